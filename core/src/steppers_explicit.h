/* Internal: the explicit steppers, registered in stepper_table.c. */
#ifndef STEPBENCH_STEPPERS_EXPLICIT_H
#define STEPBENCH_STEPPERS_EXPLICIT_H

#include "stepbench/stepper.h"

void sb_step_euler(const sb_dynamics *, double *x, double *v, double t, double h, double *s);
void sb_step_midpoint(const sb_dynamics *, double *x, double *v, double t, double h, double *s);
void sb_step_trapezoid(const sb_dynamics *, double *x, double *v, double t, double h, double *s);
void sb_step_rk4(const sb_dynamics *, double *x, double *v, double t, double h, double *s);
void sb_step_symplectic_euler(const sb_dynamics *, double *x, double *v, double t, double h,
                              double *s);
void sb_step_symplectic_euler_x_first(const sb_dynamics *, double *x, double *v, double t, double h,
                                      double *scratch);
void sb_step_verlet(const sb_dynamics *, double *x, double *v, double t, double h, double *s);

#endif
