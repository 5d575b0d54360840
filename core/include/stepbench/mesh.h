/* stepbench — triangle meshes: generators, the exact triangle-triangle
 * test, and mesh-mesh queries through the sphere tree.
 *
 * Two triangles intersect when they share a point (closed sets: touching
 * counts). Non-coplanar: their intersection is a segment whose ends lie on
 * edges, so some edge of one crosses the other triangle; each of the six
 * edge-triangle tests uses signed volumes (orientation predicates) only.
 * Coplanar: the 2-D test in the plane's dominant projection (edges cross,
 * or one triangle holds a vertex of the other). */
#ifndef STEPBENCH_MESH_H
#define STEPBENCH_MESH_H

#include <stddef.h>
#include <stdint.h>

#include "stepbench/sphere_tree.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct sb_mesh {
    size_t vertex_count, triangle_count;
    double *vertices;     ///< 3 per vertex, m
    uint32_t *triangles;  ///< 3 vertex indices per triangle
} sb_mesh;

void sb_mesh_free(sb_mesh *mesh);

/// Latitude-longitude sphere: slices >= 3 around, stacks >= 2 from pole to pole.
int sb_mesh_uv_sphere(sb_mesh *mesh, double radius, int slices, int stacks);
/// Torus around z: major radius R, tube radius r, n segments around, m around the tube.
int sb_mesh_torus(sb_mesh *mesh, double major, double minor, int n, int m);
/// A UV sphere whose vertices move radially by up to noise x radius,
/// deterministically for a seed (the poles' rings stay closed).
int sb_mesh_blob(sb_mesh *mesh, double radius, double noise, uint64_t seed, int slices, int stacks);

/// Rotates about z by angle (radians), then translates.
void sb_mesh_transform(sb_mesh *mesh, double angle_z, const double translate[3]);

/// The exact test described above; 1 when the triangles share a point.
int sb_triangles_intersect(const double *a0, const double *a1, const double *a2, const double *b0,
                           const double *b1, const double *b2);

/// A sphere tree over a mesh's triangles (each triangle's bounding sphere).
typedef struct sb_mesh_tree {
    const sb_mesh *mesh;
    double *centers, *radii;
    sb_sphere_tree tree;
} sb_mesh_tree;

int sb_mesh_tree_build(sb_mesh_tree *t, const sb_mesh *mesh);
void sb_mesh_tree_free(sb_mesh_tree *t);

/// Every intersecting triangle pair (index in a, index in b): tree against
/// tree for candidates, the exact test at the leaves. candidates (may be
/// NULL) gets the number of exact tests.
int sb_mesh_intersections(const sb_mesh_tree *a, const sb_mesh_tree *b, sb_pair_list *out, double *candidates);

/// The O(ta tb) reference: the exact test on every pair.
int sb_mesh_intersections_brute(const sb_mesh *a, const sb_mesh *b, sb_pair_list *out);

#ifdef __cplusplus
}
#endif

#endif
