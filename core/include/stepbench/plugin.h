/* stepbench — the engine plugin ABI.
 *
 * Every engine, the core included, is reached by the harness through this
 * header alone. The pattern is CLAP's / SQLite VFS's:
 *
 *   - a plugin module exports one function, SB_PLUGIN_ENTRY_NAME, returning
 *     a pointer to a static descriptor (sb_engine);
 *   - the descriptor begins with the ABI major and minor version it was
 *     built against and its own struct size. Fields are only ever appended,
 *     so a host reads the fields it knows and no further than struct_size;
 *     a different major version is refused;
 *   - instances are opaque; every call returns an sb_status, and errors come
 *     back as text in a caller-provided buffer. Nothing throws, asserts or
 *     exits across this boundary (C++ adapters catch at the extern "C" edge).
 *
 * Minor version history:
 *   1.0  descriptor, create/step/read_state/destroy, counters
 *   1.1  optional pair queries: pair_method_count, pair_methods, pairs
 *   1.2  optional mesh queries: mesh_method_count, mesh_methods, mesh_pairs
 *   1.3  rigid bodies: the scene's bodies and joints (scene.h), capability
 *        bits rigid_bodies, hinge_joints, ball_joints, optional read_bodies
 */
#ifndef STEPBENCH_PLUGIN_H
#define STEPBENCH_PLUGIN_H

#include <stddef.h>
#include <stdint.h>

#include "stepbench/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SB_ABI_MAJOR 1
#ifndef SB_ABI_MINOR /* overridable only so a test can build an "older/newer" host */
#define SB_ABI_MINOR 3
#endif

#define SB_PLUGIN_ENTRY_NAME "sb_plugin_entry"

typedef enum sb_status {
    SB_OK = 0,
    SB_ERR_INVALID = 1,      ///< bad argument (unknown method, option, value)
    SB_ERR_UNSUPPORTED = 2,  ///< the scene needs something this engine cannot do
    SB_ERR_NOMEM = 3,
    SB_ERR_NUMERIC = 4,      ///< a solve failed or produced non-finite numbers
    SB_ERR_INTERNAL = 5      ///< an engine exception or other failure
} sb_status;

typedef enum sb_precision {
    SB_PRECISION_FLOAT = 1,
    SB_PRECISION_DOUBLE = 2
} sb_precision;

/// Capability bits: what an engine can express. A scene's needs
/// (sb_scene_needs) must be a subset, or the case is skipped with a reason.
enum {
    SB_CAP_DIM2 = 1u << 0,
    SB_CAP_DIM3 = 1u << 1,
    SB_CAP_SPRINGS = 1u << 2,
    SB_CAP_SPRING_DAMPING = 1u << 3,
    SB_CAP_DRAG = 1u << 4,
    SB_CAP_PINNED = 1u << 5,
    SB_CAP_PLANE = 1u << 6,
    SB_CAP_SPHERE_COLLIDER = 1u << 7,
    SB_CAP_BOX_COLLIDER = 1u << 8,
    SB_CAP_SPHERE_CONTACTS = 1u << 9,
    SB_CAP_RESTITUTION = 1u << 10,
    SB_CAP_FRICTION = 1u << 11,
    SB_CAP_PAIR_QUERY = 1u << 12,
    /* ABI 1.3: rigid bodies (sb_scene.bodies) and their joints */
    SB_CAP_RIGID_BODIES = 1u << 13,
    SB_CAP_HINGE_JOINTS = 1u << 14,
    SB_CAP_BALL_JOINTS = 1u << 15
};
#define SB_CAP_COUNT 16

/// Name of capability bit `index` (0 .. SB_CAP_COUNT-1), e.g. "springs".
const char *sb_capability_name(unsigned index);

/// One option passed to create(): "name=value" split in two.
typedef struct sb_option {
    const char *name;
    const char *value;
} sb_option;

/// One named counter an instance reports (e.g. Newton iterations).
typedef struct sb_counter {
    const char *name;
    double value;
} sb_counter;

/// A method an engine offers (a stepper, a solver, a spring mapping).
typedef struct sb_method {
    const char *name;         ///< e.g. "rk4"
    const char *description;  ///< one line: what it maps to
    int order;                ///< expected convergence order, 0 when not applicable
    uint64_t capabilities;    ///< what this method can express (subset of the engine's)
} sb_method;

typedef struct sb_instance sb_instance;  ///< opaque, owned by the plugin

/// A triangle mesh as a mesh query sees it (ABI 1.2), borrowed.
typedef struct sb_mesh_view {
    size_t vertex_count, triangle_count;
    const double *vertices;     ///< 3 per vertex, m
    const uint32_t *triangles;  ///< 3 vertex indices per triangle
} sb_mesh_view;

/// Where a pair query writes its answer (ABI 1.1). The host owns the
/// buffer; the plugin calls grow() before writing beyond capacity.
typedef struct sb_pair_output {
    uint32_t *pairs;          ///< 2 * count indices: pair queries (i, j) with i < j; mesh queries (i in a, j in b)
    size_t count, capacity;   ///< pairs written, pairs the buffer holds
    int (*grow)(struct sb_pair_output *out, size_t capacity); ///< 0 on success
    uint64_t build_ns;        ///< time to build the structure
    uint64_t query_ns;        ///< time to find the pairs
    size_t counter_count;
    sb_counter counters[8];   ///< e.g. candidates, node tests
} sb_pair_output;

/// A rigid body's state as an engine reports it (ABI 1.3), in the frames of
/// the scene's sb_body: q turns the scene's body frame (not the principal
/// frame, where the scene gives one) into the world.
typedef struct sb_body_state {
    double x[3];      ///< centre of mass, world (m)
    double q[4];      ///< orientation, body to world, (w, x, y, z), unit
    double v[3];      ///< velocity of the centre of mass, world (m/s)
    double omega[3];  ///< angular velocity, WORLD frame (rad/s)
} sb_body_state;

typedef struct sb_engine {
    uint32_t abi_major;    ///< SB_ABI_MAJOR the plugin was built against
    uint32_t abi_minor;    ///< SB_ABI_MINOR the plugin was built against
    uint32_t struct_size;  ///< sizeof(sb_engine) as the plugin compiled it
    const char *name;      ///< engine name as used on the command line, e.g. "core"
    const char *version;   ///< engine version as the library reports it
    sb_precision precision;
    uint64_t capabilities; ///< union of the methods' capabilities
    uint32_t method_count;
    const sb_method *methods;

    /// Builds an instance simulating `scene` with `method`. On failure
    /// returns non-SB_OK, leaves *out NULL and writes one line into err.
    /// The instance may keep the scene pointer: the host keeps the scene
    /// alive and unchanged until destroy().
    sb_status (*create)(const sb_scene *scene, const char *method,
                        const sb_option *options, size_t option_count,
                        sb_instance **out, char *err, size_t err_size);
    /// Advances by h seconds.
    sb_status (*step)(sb_instance *instance, double h, char *err, size_t err_size);
    /// Copies positions and velocities, particle_count * dim doubles each
    /// (scene order, dim numbers per particle). Either pointer may be NULL.
    sb_status (*read_state)(sb_instance *instance, double *positions, double *velocities);
    void (*destroy)(sb_instance *instance);
    /// Optional (may be NULL): fills up to `capacity` counters, returns how many exist.
    size_t (*counters)(sb_instance *instance, sb_counter *out, size_t capacity);

    /* ---- ABI 1.1 ---- */
    uint32_t pair_method_count;     ///< 0: no pair queries
    const sb_method *pair_methods;
    /// Optional: the exact overlapping pairs (|c_i - c_j| < r_i + r_j) of n
    /// spheres with `method`, unsorted, with its build and query times.
    sb_status (*pairs)(const char *method, size_t n, int dim, const double *centers, const double *radii,
                       sb_pair_output *out, char *err, size_t err_size);

    /* ---- ABI 1.2 ---- */
    uint32_t mesh_method_count;     ///< 0: no mesh queries
    const sb_method *mesh_methods;
    /// Optional: triangle pairs (index in a, index in b) of two meshes that
    /// intersect, as the method finds them, with build and query times.
    sb_status (*mesh_pairs)(const char *method, const sb_mesh_view *a, const sb_mesh_view *b, sb_pair_output *out,
                            char *err, size_t err_size);

    /* ---- ABI 1.3 ---- */
    /// Optional (NULL: the engine has no rigid bodies): copies the state of
    /// each of the scene's body_count bodies, in scene order.
    sb_status (*read_bodies)(sb_instance *instance, sb_body_state *out);
    /* ABI 1.4+: append new fields here, never reorder. */
} sb_engine;

/// The one symbol each plugin module exports. The host passes its own
/// version so a plugin can adapt; the plugin returns its static descriptor
/// (or NULL if it cannot serve that host at all).
typedef const sb_engine *(*sb_plugin_entry_fn)(uint32_t host_abi_major, uint32_t host_abi_minor);

#if defined(_WIN32)
#define SB_PLUGIN_EXPORT __declspec(dllexport)
#else
#define SB_PLUGIN_EXPORT __attribute__((visibility("default")))
#endif

#ifdef __cplusplus
}
#endif

#endif
