// Simbody 3.7: a body scene's contacts (the scene's planes, and the bodies
// against each other when contact.pairs is set) as compliant contact: a
// ContactTrackerSubsystem finds the overlaps, a CompliantContactSubsystem
// turns them into Hunt-Crossley forces with Stribeck friction. Internal to
// the simbody adapter.
#pragma once

#include <Simbody.h>

#include <cstddef>
#include <memory>

#include "simbody_bodies.h"
#include "stepbench/plugin.h"

namespace sb_simbody {

/// The contact model's parameters (simbody_contacts.cpp derives them; the
/// methods' descriptions state them).
/// Composite (pair) stiffness of a brick's face vertex on a half-space, N/m.
constexpr double kBrickStiffness = 1e5;
/// Composite (pair) Hertz modulus of sphere-plane and sphere-sphere contact, Pa.
constexpr double kSphereModulus = 1e8;
/// Hunt-Crossley dissipation for a scene restitution of 0, s/m (e = 1 is 0).
constexpr double kDissipationForRestitution0 = 20.0;
/// The Stribeck friction's transition velocity, m/s: Simbody's default, set
/// explicitly unless the option transition_velocity gives another.
constexpr double kTransitionVelocity = 0.01;

/// The contact subsystems' handles. The system owns the subsystems, but the
/// compliant one keeps a reference to the tracker's handle: both live as
/// long as the instance.
struct ContactSubsystems {
    std::unique_ptr<SimTK::ContactTrackerSubsystem> tracker;
    std::unique_ptr<SimTK::CompliantContactSubsystem> compliant;
};

/// Whether the scene asks for contacts (planes or body pairs).
bool scene_has_contacts(const sb_scene &scene);

/// Refuses what Simbody's compliant contact cannot express: colliders other
/// than planes, capsules, a restitution other than 0 or 1, a box among
/// contact pairs. SB_OK or SB_ERR_UNSUPPORTED with the line naming it.
sb_status check_contacts(const sb_scene &scene, const char *method, char *err, size_t err_size);

/// Adds the contact subsystems to `system` and one contact surface per
/// plane and per body shape (after build_bodies, before realizeTopology),
/// the friction's transition velocity `transition_velocity` (m/s).
void add_contacts(const sb_scene &scene, SimTK::MultibodySystem &system, SimTK::SimbodyMatterSubsystem &matter,
                  const BodyTree &tree, double transition_velocity, ContactSubsystems &out);

}  // namespace sb_simbody
