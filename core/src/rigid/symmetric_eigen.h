/* The principal axes of an inertia tensor (internal to the core). */
#ifndef STEPBENCH_SYMMETRIC_EIGEN_H
#define STEPBENCH_SYMMETRIC_EIGEN_H

/* A = R diag(values) R^T for symmetric A (not changed; C cannot take a
 * const 2-D array without a cast): R's columns are the eigenvectors,
 * a right-handed rotation (det R = +1). */
void sb_symmetric_eigen3(double A[3][3], double values[3], double R[3][3]);

/* The unit quaternion (w, x, y, z) of rotation matrix R. */
void sb_rotation_to_quat(double R[3][3], double q[4]);

#endif
