/* What the harness measures on rigid bodies, from the states an engine
 * reads back (plugin.h's sb_body_state, the scene's frames): the
 * invariants of the whole system and how far its joints have come apart. */
#ifndef STEPBENCH_BODY_MEASURES_H
#define STEPBENCH_BODY_MEASURES_H

#include "stepbench/plugin.h"

/* Total energy: kinetic (translation and rotation) plus the potential of
 * the scene's uniform gravity, -m g . x (J). Conserved without damping. */
double sb_bodies_energy(const sb_scene *scene, const sb_body_state *states);

/* Angular momentum about the world origin, sum of x x m v + q (I w) q^-1
 * (kg m^2/s). Conserved when no torque about the origin acts: free bodies;
 * a top on a ball joint at the origin keeps its component along gravity. */
void sb_bodies_angular_momentum(const sb_scene *scene, const sb_body_state *states, double L[3]);

/* How far the joints have come apart: the largest distance between the
 * anchor as each of its two bodies carries it (the world's anchor stays
 * put), m; and the largest angle between a hinge's axis as each carries it,
 * rad (0 when the scene has no hinge). Both start at 0. */
typedef struct sb_joint_drift {
    double anchor_gap;   /* m */
    double axis_angle;   /* rad */
} sb_joint_drift;
sb_joint_drift sb_bodies_joint_drift(const sb_scene *scene, const sb_body_state *states);

/* The angle between two vectors (rad, in [0, pi]). */
double sb_vector_angle(const double a[3], const double b[3]);

#endif
