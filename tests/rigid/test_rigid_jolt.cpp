// jolt's rigid bodies and joints through its adapter (issue 23).
#include "rigid_checks.h"
