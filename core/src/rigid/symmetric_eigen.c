/* Cyclic Jacobi for a symmetric 3 x 3 matrix, and a rotation's quaternion.
 *
 * Jacobi: each rotation G in the (p, r) plane by the angle with
 * tan 2t = 2 A_pr / (A_rr - A_pp) zeroes A_pr (Golub & Van Loan 8.5.2, with
 * t = sign(theta) / (|theta| + sqrt(theta^2 + 1)), theta = (A_rr - A_pp) / (2 A_pr),
 * the smaller root, for stability); the sum of the squares off the diagonal
 * falls quadratically once small, and ten sweeps are far more than a 3 x 3
 * needs to reach round-off. The product of the rotations is R.
 *
 * Quaternion of R (Shepperd 1978): take the largest of w^2, x^2, y^2, z^2
 * from the trace and the diagonal, then the others from the off-diagonal
 * sums and differences, so no division is by a small number.
 */
#include "symmetric_eigen.h"

#include <math.h>
#include <string.h>

void sb_symmetric_eigen3(double A_in[3][3], double values[3], double R[3][3])
{
    double A[3][3];
    memcpy(A, A_in, sizeof A);
    for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j)
            R[i][j] = i == j ? 1.0 : 0.0;
    for (int sweep = 0; sweep < 10; ++sweep) {
        const double off = A[0][1] * A[0][1] + A[0][2] * A[0][2] + A[1][2] * A[1][2];
        const double diag = A[0][0] * A[0][0] + A[1][1] * A[1][1] + A[2][2] * A[2][2];
        if (off <= 1e-34 * diag)
            break;
        for (int p = 0; p < 2; ++p)
            for (int r = p + 1; r < 3; ++r) {
                if (A[p][r] == 0.0)
                    continue;
                const double theta = (A[r][r] - A[p][p]) / (2.0 * A[p][r]);
                const double t = (theta >= 0 ? 1.0 : -1.0) / (fabs(theta) + sqrt(theta * theta + 1.0));
                const double c = 1.0 / sqrt(t * t + 1.0), s = t * c;
                /* A <- G^T A G with G the rotation in the (p, r) plane */
                for (int k = 0; k < 3; ++k) {
                    const double akp = A[k][p], akr = A[k][r];
                    A[k][p] = c * akp - s * akr;
                    A[k][r] = s * akp + c * akr;
                }
                for (int k = 0; k < 3; ++k) {
                    const double apk = A[p][k], ark = A[r][k];
                    A[p][k] = c * apk - s * ark;
                    A[r][k] = s * apk + c * ark;
                }
                for (int k = 0; k < 3; ++k) {
                    const double rkp = R[k][p], rkr = R[k][r];
                    R[k][p] = c * rkp - s * rkr;
                    R[k][r] = s * rkp + c * rkr;
                }
            }
    }
    for (int i = 0; i < 3; ++i)
        values[i] = A[i][i];
    /* products of rotations have det +1 already; kept explicit for the reader */
    const double det = R[0][0] * (R[1][1] * R[2][2] - R[1][2] * R[2][1]) -
                       R[0][1] * (R[1][0] * R[2][2] - R[1][2] * R[2][0]) +
                       R[0][2] * (R[1][0] * R[2][1] - R[1][1] * R[2][0]);
    if (det < 0.0)
        for (int k = 0; k < 3; ++k)
            R[k][2] = -R[k][2];
}

void sb_rotation_to_quat(double R[3][3], double q[4])
{
    const double trace = R[0][0] + R[1][1] + R[2][2];
    if (trace >= R[0][0] && trace >= R[1][1] && trace >= R[2][2]) {
        const double w = 0.5 * sqrt(1.0 + trace);
        q[0] = w;
        q[1] = (R[2][1] - R[1][2]) / (4.0 * w);
        q[2] = (R[0][2] - R[2][0]) / (4.0 * w);
        q[3] = (R[1][0] - R[0][1]) / (4.0 * w);
    } else if (R[0][0] >= R[1][1] && R[0][0] >= R[2][2]) {
        const double x = 0.5 * sqrt(1.0 + R[0][0] - R[1][1] - R[2][2]);
        q[0] = (R[2][1] - R[1][2]) / (4.0 * x);
        q[1] = x;
        q[2] = (R[0][1] + R[1][0]) / (4.0 * x);
        q[3] = (R[0][2] + R[2][0]) / (4.0 * x);
    } else if (R[1][1] >= R[2][2]) {
        const double y = 0.5 * sqrt(1.0 - R[0][0] + R[1][1] - R[2][2]);
        q[0] = (R[0][2] - R[2][0]) / (4.0 * y);
        q[1] = (R[0][1] + R[1][0]) / (4.0 * y);
        q[2] = y;
        q[3] = (R[1][2] + R[2][1]) / (4.0 * y);
    } else {
        const double z = 0.5 * sqrt(1.0 - R[0][0] - R[1][1] + R[2][2]);
        q[0] = (R[1][0] - R[0][1]) / (4.0 * z);
        q[1] = (R[0][2] + R[2][0]) / (4.0 * z);
        q[2] = (R[1][2] + R[2][1]) / (4.0 * z);
        q[3] = z;
    }
}
