/* ODE's rigid bodies and joints (issue 23), for ode_adapter.c: the
 * methods' table entries, their option parsing, and an instance that
 * steps the scene's bodies. Internal to the ODE plugin. */
#ifndef STEPBENCH_ODE_BODIES_H
#define STEPBENCH_ODE_BODIES_H

#include <stddef.h>

#include "stepbench/plugin.h"

/// What every rigid-body method claims: 3-D bodies with hinge and ball
/// joints (ODE is 3-D; a 2-D scene is refused by these caps), colliding
/// (issue 24) with the scene's planes and, with contact.pairs, with each
/// other (sphere_contacts: every shape pair), with Coulomb friction and
/// restitution.
#define ODE_BODY_CAPS                                                                                         \
    (SB_CAP_DIM3 | SB_CAP_RIGID_BODIES | SB_CAP_HINGE_JOINTS | SB_CAP_BALL_JOINTS | SB_CAP_PLANE |               \
     SB_CAP_SPHERE_COLLIDER | SB_CAP_BOX_COLLIDER | SB_CAP_SPHERE_CONTACTS | SB_CAP_FRICTION | SB_CAP_RESTITUTION)

/// How the rigid-body methods' contacts are made, the same for all three:
/// the description strings below carry it.
#define ODE_BODY_CONTACTS                                                                                     \
    "; contacts: dSphere/dBox/dCapsule (turned to the body's y) against dPlane and each other, up to 8 "     \
    "points a pair, pyramid friction (dContactApprox1: mu times the normal force, along ODE's two "          \
    "dPlaneSpace directions of the normal, not the slip), mu and e set per contact (exact for every pair), "  \
    "dContactBounce with bounce_vel=0 (no restitution threshold), penetration pushed out by the world's "    \
    "erp/cfm (no dContactSoftERP/SoftCFM), max correcting vel inf and surface layer 0 (ODE's defaults, "     \
    "set), jointed pairs do not collide, no CCD"

/// The rigid-body methods, in the order of the descriptor's table.
#define ODE_BODY_METHOD_ENTRIES                                                                                     \
    {"gyro_implicit",                                                                                             \
     "dWorldStep (Dantzig LCP, maximal coordinates; symplectic Euler, q += h/2 w q renormalised) with the "        \
     "gyroscopic term implicit (ODE's default, Lacoursiere); world erp=0.2 cfm=1e-10; sleeping off, damping 0, "     \
     "no speed cap" ODE_BODY_CONTACTS,                                                                             \
     1, ODE_BODY_CAPS},                                                                                            \
    {"gyro_off",                                                                                                   \
     "dWorldStep (Dantzig LCP, maximal coordinates; symplectic Euler, q += h/2 w q renormalised) with the "        \
     "gyroscopic term off (dBodySetGyroscopicMode 0); world erp=0.2 cfm=1e-10; sleeping off, damping 0, no speed "   \
     "cap" ODE_BODY_CONTACTS,                                                                                      \
     1, ODE_BODY_CAPS},                                                                                            \
    {"quick_gyro_implicit",                                                                                        \
     "dWorldQuickStep (projected SOR, iterations=20, over-relaxation 1.3; maximal coordinates) with the "          \
     "gyroscopic term implicit (ODE's default); world erp=0.2 cfm=1e-10; sleeping off, damping 0, no speed cap; "    \
     "its random row order seeded with dRandSetSeed(0) at create"                                                 \
     ODE_BODY_CONTACTS,                                                                                           \
     1, ODE_BODY_CAPS }

#define ODE_BODY_METHOD_COUNT 3

/// The settings a rigid-body method runs with, every one explicit.
typedef struct ode_body_settings {
    int gyroscopic;  ///< dBodySetGyroscopicMode: 1 implicit (ODE's default), 0 off
    int quickstep;   ///< 0: dWorldStep, 1: dWorldQuickStep
    int iterations;  ///< dWorldQuickStep's iterations, ODE's default 20
    double erp;      ///< the world's error reduction parameter, (0, 1], ODE's default 0.2
    double cfm;      ///< the world's constraint force mixing, > 0, ODE's default 1e-10
} ode_body_settings;

/// The index of a rigid-body method (0 .. ODE_BODY_METHOD_COUNT-1), or -1.
int ode_body_method(const char *name);

/// Parses a rigid-body method's options (erp, cfm; iterations for the
/// quickstep one) into `out`, starting from ODE's defaults. 0 on success,
/// else a one-line message in err.
int ode_body_settings_parse(int method, const sb_option *options, size_t option_count, ode_body_settings *out,
                            char *err, size_t err_size);

typedef struct ode_bodies ode_bodies;

/// Builds the scene's bodies and joints in a new dWorld, and their contact
/// geoms when the scene has colliders or contact.pairs. The scene must hold
/// bodies, joints and plane colliders alone (particles, springs and sphere
/// or box colliders are refused with SB_ERR_UNSUPPORTED). dInitODE2 must
/// have been called.
sb_status ode_bodies_create(const sb_scene *scene, const char *method, const ode_body_settings *settings,
                            ode_bodies **out, char *err, size_t err_size);
sb_status ode_bodies_step(ode_bodies *bodies, double h, char *err, size_t err_size);
/// Every body's state in the scene's frames (plugin.h's sb_body_state).
void ode_bodies_read(const ode_bodies *bodies, sb_body_state *out);
void ode_bodies_destroy(ode_bodies *bodies);

#endif
