/* A reported body state and the principal-frame body it stands for.
 *
 * The steppers and the invariants keep a body in its principal frame
 * (diagonal inertia, body-frame omega). A scene's body frame may differ from
 * it by the rotation f = inertia_frame (principal axes in body
 * coordinates), and plugin.h's sb_body_state gives omega in the world, so
 *   q_principal = q_body f,     omega_principal = q_principal^-1 omega_world q_principal,
 * and back: q_body = q_principal f^-1, omega_world = q_principal omega_principal q_principal^-1.
 */
#include "stepbench/quaternion.h"
#include "stepbench/rigid_body.h"

sb_body_state sb_body_start(const sb_body *b)
{
    sb_body_state st;
    for (int d = 0; d < 3; ++d) {
        st.x[d] = b->x[d];
        st.v[d] = b->v[d];
        st.omega[d] = b->omega[d];
    }
    for (int d = 0; d < 4; ++d)
        st.q[d] = b->q[d];
    return st;
}

sb_rigid_body sb_rigid_from_body_state(const sb_body *b, const sb_body_state *st)
{
    sb_rigid_body r;
    r.mass = b->mass;
    for (int d = 0; d < 3; ++d) {
        r.inertia[d] = b->inertia[d];
        r.state.x[d] = st->x[d];
        r.state.v[d] = st->v[d];
    }
    sb_quat_mul(st->q, b->inertia_frame, r.state.q);
    sb_quat_rotate_inverse(r.state.q, st->omega, r.state.omega);
    return r;
}

sb_body_state sb_rigid_to_body_state(const sb_body *b, const sb_rigid_body *r)
{
    sb_body_state st;
    const double *f = b->inertia_frame;
    const double f_inverse[4] = {f[0], -f[1], -f[2], -f[3]};
    for (int d = 0; d < 3; ++d) {
        st.x[d] = r->state.x[d];
        st.v[d] = r->state.v[d];
    }
    sb_quat_mul(r->state.q, f_inverse, st.q);
    sb_quat_rotate(r->state.q, r->state.omega, st.omega);
    return st;
}
