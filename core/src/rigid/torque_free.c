/* Euler's equations of a torque-free body in closed form.
 *
 * In principal axes labelled so that J1 < J2 < J3 (and right-handed),
 *   J1 u1' = (J2 - J3) u2 u3,  J2 u2' = (J3 - J1) u3 u1,  J3 u3' = (J1 - J2) u1 u2,
 * with E = sum J u^2 / 2 and M^2 = sum J^2 u^2 constant. For M^2 > 2 E J2
 * (Landau & Lifshitz section 37):
 *   u1 = A1 cn tau, u2 = A2 sn tau, u3 = A3 dn tau,  tau = s t + tau0,
 *   A1^2 = (2 E J3 - M^2) / (J1 (J3 - J1)),  A2^2 = (2 E J3 - M^2) / (J2 (J3 - J2)),
 *   A3^2 = (M^2 - 2 E J1) / (J3 (J3 - J1)),  s^2 = (J3 - J2)(M^2 - 2 E J1) / (J1 J2 J3),
 *   m = k^2 = (J2 - J1)(2 E J3 - M^2) / ((J3 - J2)(M^2 - 2 E J1)).
 * For M^2 < 2 E J2 the same formulas hold with labels 1 and 3 exchanged.
 *
 * Labels. A relabelling keeps the equations' cyclic form when it is an even
 * permutation; an odd one (a transposition) flips every sign, undone by
 * negating the component the transposition leaves in place. So
 * u_i = sign_i w_axis_i.
 *
 * Signs. Put u1 = s1 A1 cn, u2 = s2 A2 sn, u3 = s3 A3 dn with A, s > 0 and
 * differentiate (sn' = cn dn, cn' = -sn dn, dn' = -m sn cn): each equation
 * asks s1 s2 s3 = sign(J3 - J1) (+1 when M^2 > 2 E J2, -1 after the exchange).
 * dn > 0, so s3 = sign(u3(0)); cn takes both signs, so s1 = +1 and
 * s2 = sign(J3 - J1) s3. The phase: sn tau0 = u2 / (s2 A2), cn tau0 = u1 / A1,
 * i.e. am tau0 = atan2 of the two and tau0 = F(am tau0 | m).
 */
#include "stepbench/torque_free.h"

#include "stepbench/elliptic.h"

#include <math.h>

static double sign_of(double x)
{
    return x < 0.0 ? -1.0 : 1.0;
}

int sb_torque_free_init(sb_torque_free *tf, const double inertia[3], const double w0[3])
{
    /* ascending order of the moments; an odd permutation negates the fixed one */
    int a[3] = {0, 1, 2};
    int swaps = 0;
    for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2 - i; ++j)
            if (inertia[a[j]] > inertia[a[j + 1]]) {
                int t = a[j];
                a[j] = a[j + 1];
                a[j + 1] = t;
                ++swaps;
            }
    double s[3] = {1.0, 1.0, 1.0};
    if (swaps % 2)
        for (int i = 0; i < 3; ++i)
            if (a[i] == i)
                s[i] = -1.0;
    double J[3], u[3];
    for (int i = 0; i < 3; ++i) {
        J[i] = inertia[a[i]];
        u[i] = s[i] * w0[a[i]];
    }
    if (!(J[0] < J[1] && J[1] < J[2]))
        return -1;
    double E = 0.5 * (J[0] * u[0] * u[0] + J[1] * u[1] * u[1] + J[2] * u[2] * u[2]);
    double M2 = J[0] * J[0] * u[0] * u[0] + J[1] * J[1] * u[1] * u[1] + J[2] * J[2] * u[2] * u[2];
    if (M2 == 0.0 || fabs(M2 - 2.0 * E * J[1]) <= 1e-12 * M2)
        return -1;
    if (M2 < 2.0 * E * J[1]) {  /* exchange labels 1 and 3, negating label 2 */
        int t = a[0];
        a[0] = a[2];
        a[2] = t;
        double ts = s[0];
        s[0] = s[2];
        s[2] = ts;
        s[1] = -s[1];
        for (int i = 0; i < 3; ++i) {
            J[i] = inertia[a[i]];
            u[i] = s[i] * w0[a[i]];
        }
    }
    double A1 = sqrt((2.0 * E * J[2] - M2) / (J[0] * (J[2] - J[0])));
    double A2 = sqrt((2.0 * E * J[2] - M2) / (J[1] * (J[2] - J[1])));
    double A3 = sqrt((M2 - 2.0 * E * J[0]) / (J[2] * (J[2] - J[0])));
    double s3 = sign_of(u[2]), s2 = sign_of(J[2] - J[0]) * s3;
    tf->m = (J[1] - J[0]) * (2.0 * E * J[2] - M2) / ((J[2] - J[1]) * (M2 - 2.0 * E * J[0]));
    tf->rate = sqrt((J[2] - J[1]) * (M2 - 2.0 * E * J[0]) / (J[0] * J[1] * J[2]));
    /* a steady spin about the least or the largest axis has A1 = A2 = 0: any phase */
    tf->tau0 = A1 > 0.0 && A2 > 0.0 ? sb_elliptic_f(atan2(u[1] / (s2 * A2), u[0] / A1), tf->m) : 0.0;
    tf->quarter = sb_elliptic_k(tf->m);
    for (int i = 0; i < 3; ++i) {
        tf->axis[i] = a[i];
        tf->sign[i] = s[i];
        tf->J[i] = J[i];
    }
    tf->amplitude[0] = A1;
    tf->amplitude[1] = s2 * A2;
    tf->amplitude[2] = s3 * A3;
    tf->energy = E;
    tf->momentum = sqrt(M2);
    return 0;
}

void sb_torque_free_omega(const sb_torque_free *tf, double t, double w[3])
{
    double sn, cn, dn;
    sb_jacobi(tf->rate * t + tf->tau0, tf->m, &sn, &cn, &dn);
    double u[3] = {tf->amplitude[0] * cn, tf->amplitude[1] * sn, tf->amplitude[2] * dn};
    for (int i = 0; i < 3; ++i)
        w[tf->axis[i]] = tf->sign[i] * u[i];
}

int sb_torque_free_flip_axis(const sb_torque_free *tf)
{
    return tf->axis[1];
}

double sb_torque_free_flip_interval(const sb_torque_free *tf)
{
    return 2.0 * tf->quarter / tf->rate;
}

/* sn changes sign where tau is a multiple of 2K: the first such tau > tau0. */
double sb_torque_free_first_flip(const sb_torque_free *tf)
{
    double half_period = 2.0 * tf->quarter;
    double next = half_period * (floor(tf->tau0 / half_period) + 1.0);
    return (next - tf->tau0) / tf->rate;
}
