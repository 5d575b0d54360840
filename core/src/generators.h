/* Internal: scene generators (chain, cloth, sphere_cloud).
 *
 * The loader parses a generator's "params" into one of these structs
 * (see the tables in scene_load.c) and the generator fills the scene's
 * particles and springs. Other top-level fields (gravity, duration, drag,
 * contact, ...) apply as in any scene.
 */
#ifndef STEPBENCH_GENERATORS_H
#define STEPBENCH_GENERATORS_H

#include <stddef.h>

#include "stepbench/scene.h"

/// n particles on the x axis, `spacing` apart, particle 0 pinned, a spring
/// between neighbours. One link may be made stiffer (stiff_link >= 0).
typedef struct sb_chain_params {
    long long n;            ///< particles, >= 2; default 10
    double spacing;         ///< m, > 0; default 1
    double rest;            ///< spring rest length, m, >= 0; default (negative) = spacing
    double k;               ///< N/m; default 100
    double damping;         ///< N s/m along each spring; default 0
    double mass;            ///< kg per particle; default 1
    double radius;          ///< m; default 0
    long long stiff_link;   ///< index of the stiff spring (0 .. n-2); default -1 = none
    double stiff_k;         ///< its stiffness, N/m; default 1e4 * k
} sb_chain_params;

/// An n x n grid, structural springs between row/column neighbours and shear
/// springs across each cell's diagonals; the two corners of row 0 pinned.
/// 3-D: horizontal at y = height, rows along z. 2-D: a net hanging in the
/// x-y plane, rows going down from y = height.
typedef struct sb_cloth_params {
    long long n;        ///< particles per side, >= 2; default 16
    double spacing;     ///< m; default 0.1
    double k;           ///< structural stiffness, N/m; default 1000
    double shear_k;     ///< shear stiffness, N/m; default (negative) = k
    double damping;     ///< N s/m on every spring; default 0
    double mass;        ///< kg per particle; default 0.01
    double height;      ///< m; default 1
    double radius;      ///< m; default 0
} sb_cloth_params;

typedef enum sb_cloud_distribution { SB_CLOUD_UNIFORM = 0, SB_CLOUD_CLUSTERED = 1 } sb_cloud_distribution;

/// n spheres at rest in a cube [0, L]^dim sized so that each has on average
/// `neighbours` overlapping partners (uniform case). Clustered: centres
/// drawn around `clusters` uniform cluster centres with an approximately
/// normal spread. Deterministic for a seed on every IEEE-754 machine: the
/// generator uses only integer arithmetic, +, -, *, / and sqrt.
typedef struct sb_cloud_params {
    long long n;                        ///< spheres, >= 1; default 1000
    long long seed;                     ///< default 1
    sb_cloud_distribution distribution; ///< default uniform
    double radius;                      ///< mean radius, m, > 0; default 0.5
    double radius_spread;               ///< radii uniform in r (1 +- spread), [0, 1); default 0
    double neighbours;                  ///< mean overlapping partners, > 0; default 4
    long long clusters;                 ///< clustered only; default 0 = max(1, n / 1000)
    double mass;                        ///< kg; default 1
} sb_cloud_params;

sb_chain_params sb_chain_params_default(void);
sb_cloth_params sb_cloth_params_default(void);
sb_cloud_params sb_cloud_params_default(void);

/* Each fills scene->particles/springs (scene->dim set by the caller);
 * 0 on success, else a message (without file prefix) in err. */
int sb_generate_chain(const sb_chain_params *p, sb_scene *scene, char *err, size_t err_size);
int sb_generate_cloth(const sb_cloth_params *p, sb_scene *scene, char *err, size_t err_size);
int sb_generate_cloud(const sb_cloud_params *p, sb_scene *scene, char *err, size_t err_size);

/// Bytes a scene of this many particles and springs needs, and whether the
/// machine has them (physical memory); used before allocating.
int sb_scene_fits_memory(size_t particles, size_t springs, char *err, size_t err_size);

#endif
