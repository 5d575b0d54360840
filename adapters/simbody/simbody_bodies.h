// Simbody 3.7: a scene's rigid bodies and joints as a tree of mobilized
// bodies (reduced coordinates), its initial state, and the read-back in
// plugin.h's frames. Internal to the simbody adapter.
#pragma once

#include <Simbody.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "stepbench/plugin.h"

namespace sb_simbody {

/// Where each of the scene's bodies lives in the Simbody system.
struct BodyTree {
    std::vector<SimTK::MobilizedBodyIndex> mobilized;  ///< scene order
    std::vector<uint32_t> parent;                      ///< the body's parent in the tree, SB_WORLD for Ground
    std::vector<int> joint;                            ///< the joint that mobilizes it, -1 for a free root
    std::vector<SimTK::Quaternion> last_q;             ///< the last q read back (its sign kept continuous)
};

/// Whether the scene has rigid bodies (a host of ABI < 1.3 fills no bodies).
bool scene_has_bodies(const sb_scene &scene);

/// Refuses what the rigid-body mapping cannot express: particles, springs
/// or drag beside the bodies (their contacts: simbody_contacts.h). SB_OK or SB_ERR_UNSUPPORTED with a line.
sb_status check_body_scene(const sb_scene &scene, char *err, size_t err_size);

/// Adds one mobilized body per scene body to `matter`, walking the joints
/// from Ground: a body joined to its parent by a hinge gets a Pin, by a
/// ball a Ball, and the root of a tree that no joint holds to the world a
/// Free (3-D) or Planar (2-D) mobilizer on Ground. A loop of joints is
/// refused (SB_ERR_UNSUPPORTED): a tree of mobilizers has none.
sb_status build_bodies(const sb_scene &scene, SimTK::SimbodyMatterSubsystem &matter, BodyTree &tree, char *err,
                       size_t err_size);

/// Sets every mobilizer's q and u in `state` (topology realized) from the
/// scene's initial poses and velocities, then checks that the assembled
/// state reproduces them: a velocity that does not fit its joint is
/// refused (SB_ERR_UNSUPPORTED: reduced coordinates start on the joints).
sb_status fit_initial_state(const sb_scene &scene, const SimTK::MultibodySystem &system,
                            const SimTK::SimbodyMatterSubsystem &matter, const BodyTree &tree, SimTK::State &state,
                            char *err, size_t err_size);

/// The bodies' state in plugin.h's frames: the scene body frame's pose
/// (COM and q, body to world, (w, x, y, z)), COM velocity and world omega.
/// A 2-D scene reads back its planar form exactly (q about z, omega along z).
void read_bodies(const sb_scene &scene, const SimTK::MultibodySystem &system,
                 const SimTK::SimbodyMatterSubsystem &matter, BodyTree &tree, const SimTK::State &state,
                 sb_body_state *out);

}  // namespace sb_simbody
