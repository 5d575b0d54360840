/// The closed form of a torque-free asymmetric rigid body (Euler's
/// equations solved by Jacobi elliptic functions; Landau & Lifshitz,
/// Mechanics, section 37): the body-frame angular velocity at any time, the
/// invariants, and when the spin about the intermediate axis flips.
#ifndef STEPBENCH_TORQUE_FREE_H
#define STEPBENCH_TORQUE_FREE_H

#ifdef __cplusplus
extern "C" {
#endif

/// What sb_torque_free_init() derives from the moments and the start.
typedef struct sb_torque_free {
    int axis[3];       ///< the LL labels 1, 2, 3 as body axes: u_i = sign[i] w[axis[i]]
    double sign[3];    ///< +-1, keeping Euler's equations in their cyclic form
    double J[3];       ///< the moments in LL order (kg m^2)
    double amplitude[3]; ///< u1 = A1 cn, u2 = A2 sn, u3 = A3 dn, with signs folded in (rad/s)
    double m;          ///< the elliptic parameter k^2, in (0, 1)
    double rate;       ///< tau = rate t + tau0 (1/s)
    double tau0;       ///< the phase at t = 0
    double quarter;    ///< K(m)
    double energy;     ///< E = w.Iw / 2 (J)
    double momentum;   ///< |L| = |Iw| (kg m^2/s)
} sb_torque_free;

/// Derives the closed form of the body with principal moments `inertia`
/// (any order) started at body-frame w0. 0 on success; -1 when it has none
/// of this form: two equal moments (a symmetric top), w0 = 0, or a start
/// on the separatrix (M^2 = 2 E I2 to 1e-12).
int sb_torque_free_init(sb_torque_free *tf, const double inertia[3], const double w0[3]);

/// The body-frame angular velocity at time t (rad/s).
void sb_torque_free_omega(const sb_torque_free *tf, double t, double w[3]);

/// The body axis whose angular velocity changes sign (the intermediate
/// one: its sn component), the time of its first sign change after t = 0,
/// and the time between sign changes (half the period of the motion), s.
int sb_torque_free_flip_axis(const sb_torque_free *tf);
double sb_torque_free_first_flip(const sb_torque_free *tf);
double sb_torque_free_flip_interval(const sb_torque_free *tf);

#ifdef __cplusplus
}
#endif
#endif
