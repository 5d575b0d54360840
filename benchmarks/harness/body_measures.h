/* What the harness measures on rigid bodies, from the states an engine
 * reads back (plugin.h's sb_body_state, the scene's frames): the
 * invariants of the whole system and how far its joints have come apart. */
#ifndef STEPBENCH_BODY_MEASURES_H
#define STEPBENCH_BODY_MEASURES_H

#include "stepbench/plugin.h"

/* Total energy: kinetic (translation and rotation) plus the potential of
 * the scene's uniform gravity, -m g . x (J). Conserved without damping. */
double sb_bodies_energy(const sb_scene *scene, const sb_body_state *states);

/* The energy a body scene's drift is measured against: the start's kinetic
 * energy and gravity's work over the scene's reach, sum m |g| D with D the
 * diagonal of the box of the start's centres of mass and joint anchors
 * (J, > 0 unless nothing moves). For a free body without gravity it is E0,
 * so the drift is the energy's relative change; for a chain released at
 * rest (E0 = 0) it is about the energy the fall can exchange. */
double sb_bodies_energy_scale(const sb_scene *scene, const sb_body_state *states);

/* Angular momentum about the world origin, sum of x x m v + q (I w) q^-1
 * (kg m^2/s). Conserved when no torque about the origin acts: free bodies;
 * a top on a ball joint at the origin keeps its component along gravity. */
void sb_bodies_angular_momentum(const sb_scene *scene, const sb_body_state *states, double L[3]);

/* The angular momentum a jointed scene keeps along gravity: with one joint
 * to the world, a ball, and gravity the only other force, the world's
 * force acts at the anchor and gravity's torque about it, (x - a) x m g,
 * is perpendicular to g, so L about the anchor has a conserved component
 * along g (a heavy top's L_z). 1 with that component in *along (kg m^2/s)
 * and |L| about the anchor in *size (its scale); 0 when the scene has no
 * such joint or no gravity. */
int sb_bodies_axial_momentum(const sb_scene *scene, const sb_body_state *states, double *along, double *size);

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

/* The points the harness follows, so that every kind measures bodies as it
 * measures particles: each particle, then for each body its centre of mass
 * and the tips of its body axes at SB_BODY_ARM (dim of them; 2-D: x and y).
 * An axis tip's error is the orientation error in rad times the arm, so a
 * position error of a body scene reads as metres and radians at 1 m. */
#define SB_BODY_ARM 1.0
size_t sb_scene_point_count(const sb_scene *scene);
/* Writes the bodies' points (positions and velocities, dim numbers each)
 * at x and v: body_count * (1 + dim) points. */
void sb_body_points(const sb_scene *scene, const sb_body_state *states, double *x, double *v);

/* The bodies' spin angular momentum, sum of q (I w) q^-1 (world, about each
 * centre of mass): conserved by free bodies under uniform gravity. */
void sb_bodies_spin(const sb_scene *scene, const sb_body_state *states, double L[3]);
