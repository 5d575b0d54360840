/* stepbench — bounding-sphere hierarchy over spheres.
 *
 * Top-down build: a node's primitives are split at the middle of the
 * longest axis of their bounding box (at the median when one side would be
 * empty). A leaf's sphere is centred at its primitives' box centre with the
 * smallest radius containing them; an internal node's at the centre of its
 * children's box, radius tight over the children. Each node also keeps its
 * box, tested first. Nodes live in one flat
 * array (top-down: depth-first, children after their parent); traversals
 * use an explicit stack. Leaves hold up to SB_TREE_LEAF primitives (one,
 * for the incremental strategy). Bottom-up and incremental builds are in
 * sb_sphere_tree_build_with().
 *
 * Pairs overlap when |c_i - c_j| < r_i + r_j (touching is not overlapping).
 */
#ifndef STEPBENCH_SPHERE_TREE_H
#define STEPBENCH_SPHERE_TREE_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

#define SB_TREE_LEAF 8

typedef struct sb_tree_node {
    double center[3];
    double radius;
    uint32_t first, count; ///< leaf: primitives order[first .. first+count)
    uint32_t left, right;  ///< internal: child node indices (count == 0)
} sb_tree_node;

/// The lecture's three construction strategies.
typedef enum sb_tree_strategy {
    SB_TREE_TOP_DOWN = 0,    ///< split the longest axis at its middle (median fallback)
    SB_TREE_BOTTOM_UP = 1,   ///< cluster neighbours: leaves in Morton order, adjacent nodes paired level by level
    SB_TREE_INCREMENTAL = 2  ///< insert one by one, descending towards the child that grows least
} sb_tree_strategy;

typedef struct sb_sphere_tree {
    int dim;
    uint32_t root;          ///< index of the root node
    size_t n;               ///< primitives
    const double *centers;  ///< borrowed: n * dim
    const double *radii;    ///< borrowed: n
    sb_tree_node *nodes;
    size_t node_count;
    uint32_t *order;        ///< primitive indices, leaves' ranges index into it
    double built_radius_sum;///< sum of node radii right after the build
    /// The primitives in tree order, 4 doubles each (centre zero-padded to 3,
    /// radius): a leaf's primitives are contiguous, so its tests stream
    /// through memory instead of gathering through `order`. Refreshed by
    /// every refit.
    double *packed;
    /// Each node's bounding box, 6 doubles (lo[3], hi[3]), beside its sphere:
    /// the cheap first reject of a node test, tighter than the sphere for
    /// box-like clusters. Widened like the spheres so it never loses a pair.
    double *boxes;
} sb_sphere_tree;

/// A growable list of pairs (i < j), two indices each.
typedef struct sb_pair_list {
    uint32_t *pairs;
    size_t count, capacity;
} sb_pair_list;

void sb_pair_list_free(sb_pair_list *list);
/// Sorts by (i, j).
void sb_pair_list_sort(sb_pair_list *list);

typedef struct sb_tree_stats {
    unsigned long long node_tests;     ///< sphere-sphere tests between nodes
    unsigned long long primitive_tests;///< exact tests between primitives
} sb_tree_stats;

/// Builds over n spheres (centres dim-long each, radii) top-down; 0 on success.
int sb_sphere_tree_build(sb_sphere_tree *tree, int dim, size_t n, const double *centers, const double *radii);
/// The same with a chosen strategy. Whatever the strategy, node spheres end
/// tight over their children (leaves: over their primitives).
int sb_sphere_tree_build_with(sb_sphere_tree *tree, sb_tree_strategy strategy, int dim, size_t n,
                              const double *centers, const double *radii);
void sb_sphere_tree_free(sb_sphere_tree *tree);

/// Recomputes every node's sphere for moved primitives (same topology).
/// Returns the degradation: sum of node radii now over the sum at build;
/// rebuild when it passes SB_TREE_REBUILD_RATIO.
double sb_sphere_tree_refit(sb_sphere_tree *tree);
#define SB_TREE_REBUILD_RATIO 1.5

/// All overlapping pairs of the tree's own primitives, appended to out.
int sb_sphere_tree_self_pairs(const sb_sphere_tree *tree, sb_pair_list *out, sb_tree_stats *stats);

/// All pairs (i in a, j in b) overlapping between two trees (tree against
/// tree, descending the larger node); pairs are (index in a, index in b).
int sb_sphere_tree_cross_pairs(const sb_sphere_tree *a, const sb_sphere_tree *b, sb_pair_list *out,
                               sb_tree_stats *stats);

/// Primitives overlapping the sphere (center, radius); radius 0 is a point
/// query (the point strictly inside a primitive).
int sb_sphere_tree_query_sphere(const sb_sphere_tree *tree, const double *center, double radius,
                                sb_pair_list *out, sb_tree_stats *stats);

/// The O(n^2) reference: every pair i < j with |c_i - c_j| < r_i + r_j.
int sb_brute_force_pairs(int dim, size_t n, const double *centers, const double *radii, sb_pair_list *out,
                         sb_tree_stats *stats);

#ifdef __cplusplus
}
#endif

#endif
