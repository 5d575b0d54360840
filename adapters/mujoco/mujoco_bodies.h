/* The MuJoCo adapter's rigid bodies and joints (internal to the adapter):
 * the scene's bodies as an MJCF kinematic tree in reduced coordinates, the
 * scene's velocities as qvel, and the bodies read back in plugin.h's frames.
 * Also the growable text both MJCF writers use. */
#ifndef SB_MUJOCO_BODIES_H
#define SB_MUJOCO_BODIES_H

#include <mujoco/mujoco.h>
#include <stddef.h>

#include "stepbench/plugin.h"

/// Growable text; `failed` once an allocation or a format failed.
typedef struct mujoco_text {
    char *s;
    size_t length, capacity;
    int failed;
} mujoco_text;

/// printf onto the end of t.
void mujoco_put(mujoco_text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/// The scene's bodies (body_count of them, 0 for a host of ABI <= 1.2).
size_t mujoco_scene_body_count(const sb_scene *s);

/// The tree of a scene's bodies, found by walking from the world.
typedef struct mujoco_tree {
    size_t count;  ///< the scene's bodies
    int *parent;   ///< per body: the parent body, -1 for the world
    int *joint;    ///< per body: the scene's joint to its parent, -1 when free (a <freejoint/> root)
    int *body_id;  ///< per body: its id in the mjModel (after mujoco_tree_attach)
} mujoco_tree;

/// MJCF text in parts: part 0 is "scene.xml", part k "part<k>.xml" (a chain
/// deeper than MuJoCo's XML parser nests goes on in included parts).
typedef struct mujoco_files {
    size_t count, capacity;
    mujoco_text *part;
    int failed;
} mujoco_files;

void mujoco_files_free(mujoco_files *files);

/// How a body scene's contacts are made (the rigid methods' options;
/// mujoco_bodies.c derives each from MuJoCo's soft-contact model).
typedef struct mujoco_contact_settings {
    int elliptic;      ///< 0: pyramidal friction cone (MuJoCo's default), 1: elliptic (option cone)
    double impedance;  ///< solimp d, dmin = dmax, in [0.0001, 0.9999]; default 0.9999 (MuJoCo's 0.9 .. 0.95)
    double timeconst;  ///< s, > 0: the contact spring's 1/omega0; default 0.02 (MuJoCo's default timeconst)
} mujoco_contact_settings;

/// The defaults above.
mujoco_contact_settings mujoco_contact_settings_default(void);

/// The scene's contact restitution as the damping ratio of MuJoCo's contact
/// spring (mujoco_bodies.c derives it); 1 (critical) for e <= exp(-2).
double mujoco_damping_ratio(double restitution);

/// Finds the tree and writes the scene as MJCF (integrator: "Euler", "RK4"
/// or "implicit"; contacts as `contact` says) into *files. On failure returns non-zero with a one-line
/// reason in err and the status in *status (SB_ERR_UNSUPPORTED for a loop or
/// velocities no tree of joints can have, SB_ERR_INVALID for a joint naming
/// no body, SB_ERR_NOMEM) and *files empty. The tree's arrays are the
/// caller's to free with mujoco_tree_free, whatever the outcome.
int mujoco_bodies_mjcf(const sb_scene *s, const char *integrator, const mujoco_contact_settings *contact,
                       mujoco_tree *tree, mujoco_files *files, sb_status *status, char *err, size_t err_size);

/// After the model is loaded: each body's id, and the scene's velocities as
/// qvel (free: world v and body-frame omega; hinge: the relative turn rate
/// about the axis; ball: the relative omega in the child's frame).
/// Non-zero with a reason in err when a body is missing from the model.
int mujoco_tree_attach(mujoco_tree *tree, const sb_scene *s, const mjModel *m, mjData *d, char *err, size_t err_size);

/// The bodies in plugin.h's frames from qpos and qvel (runs MuJoCo's
/// kinematics and com velocities on d first).
void mujoco_bodies_read(const mujoco_tree *tree, const mjModel *m, mjData *d, sb_body_state *out);

void mujoco_tree_free(mujoco_tree *tree);

#endif
