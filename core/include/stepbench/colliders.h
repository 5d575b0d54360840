/* stepbench — static colliders as implicit surfaces H(x) = 0, solid where
 * H < 0, and the geometry collision response needs: the signed distance
 * of a particle's surface, the outward normal, and where a segment first
 * reaches the surface. A particle of radius r touches when H(x) < r. */
#ifndef STEPBENCH_COLLIDERS_H
#define STEPBENCH_COLLIDERS_H

#include "stepbench/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Signed distance H(x) (m) of point x (3 numbers) from the collider's
/// surface, positive on the free side. Exact for planes, spheres and
/// boxes (outside: Euclidean distance; inside: minus the distance to the
/// nearest face).
double sb_collider_distance(const sb_collider *c, const double *x);

/// Unit normal at x pointing to the free side (the gradient of H).
void sb_collider_normal(const sb_collider *c, const double *x, double *n);

/// The first fraction f in [0, 1] of the segment a -> b at which a sphere
/// of radius r centred on it touches the collider (H = r), or -1 when it
/// does not along the segment. Planes and spheres are exact; a box is
/// treated as the box grown by r on every side (its rounded edges and
/// corners become square, so near an edge contact is found up to
/// (sqrt(3) - 1) r early).
double sb_collider_first_touch(const sb_collider *c, const double *a, const double *b, double r);

#ifdef __cplusplus
}
#endif

#endif
