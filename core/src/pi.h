/* pi to double precision, for the core's C files (M_PI is not ISO C). */
#ifndef STEPBENCH_PI_H
#define STEPBENCH_PI_H
#define SB_PI 3.14159265358979323846
#endif
