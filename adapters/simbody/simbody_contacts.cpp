// Simbody 3.7: the scene's contacts (simbody_contacts.h).
//
// Which subsystem. Simbody has two: HuntCrossleyForce on a
// GeneralContactSubsystem handles point contacts of spheres and half-spaces
// only; CompliantContactSubsystem on a ContactTrackerSubsystem has, besides
// Hertz sphere-sphere and sphere-half-space contact (HertzCircular), the
// brick-half-space penalty contact (BrickHalfSpacePenalty) a box on a slope
// needs. So the latter. Its force generators (CompliantContactSubsystem.cpp):
//   - sphere-plane, sphere-sphere (Hertz, Hunt-Crossley):
//         f_n = (4/3) sqrt(R) E x^(3/2) (1 + (3/2) c x'),
//     x the overlap, R = r1 r2/(r1 + r2) (r for a sphere on a plane),
//     E = (s1 E1^(2/3))^(3/2) with s1 = E2^(2/3)/(E1^(2/3) + E2^(2/3)),
//     c = c1 s1 + c2 (1 - s1);
//   - brick-plane: at each of the (up to four) vertices of the brick's face
//     most antiparallel to the plane's normal that are under the plane,
//         f_n = k x (1 + c x'),  k = k1 k2/(k1 + k2),  c = c1 s1 + c2 (1 - s1);
//     no brick-brick, brick-sphere or capsule contact exists (the default
//     generator for any other pair does nothing, so those are refused);
//   - friction at every such point: f_t = mu(|u|/vt) f_n against the slip u,
//     mu the Stribeck curve of (static, dynamic, viscous) coefficients:
//     us step5(v) for v = |u|/vt < 1 (step5 the quintic smooth step, so mu
//     rises from 0 at no slip: there is no true sticking, a held body
//     creeps at a fraction of vt), from us down to ud for 1 <= v < 3, ud
//     beyond (plus uv v, here 0). A circular cone at each point; each
//     coefficient combines as 2 mu1 mu2/(mu1 + mu2).
// Mapping (every surface gets the same material, so every combine returns
// the scene's mu and c; the stiffness combines in series, so each surface
// gets twice the pair's brick stiffness and 2^(3/2) times its modulus):
//   - mu_s = mu_d = the scene's mu, mu_v = 0: sliding faster than 3 vt is
//     Coulomb's mu exactly; vt = 0.01 m/s (Simbody's default, set);
//   - a brick vertex on a plane: k = 1e5 N/m (the pair's), so a 1 kg box
//     resting on a face sinks m g cos(theta) / (4 k) = 2.45e-5 m on flat
//     ground (2.12e-5 m on the 30 degree slope), the normal mode at
//     sqrt(4 k / m) = 632 rad/s (h w = 0.63 at 1e-3 s);
//   - spheres: E = 1e8 Pa (the pair's), so a 1 kg ball of r = 0.1 m rests
//     (m g / ((4/3) sqrt(r) E))^(2/3) = 3.8e-5 m deep, the normal mode at
//     sqrt((3/2) m g / x0) / sqrt(m) = 623 rad/s;
//   - restitution: Hunt-Crossley's c is a speed-dependent restitution,
//     e ~ 1 - (2/3) c v for small c v (Hertz), so only the ends map: e = 1
//     is c = 0 (Hertz and the penalty spring conserve energy), e = 0 is
//     c = 20 s/m (a 1 m/s impact leaves at 0.033 m/s, measured; a resting
//     contact's mode is damped at zeta = c m g / (2 sqrt(K m)), 0.13 for
//     the box, 0.24 for the ball, K its normal stiffness there); any other
//     e is refused;
//   - a plane n.x >= offset is outside: Simbody's HalfSpace is the solid
//     x > 0 of its frame with outward normal -x (ContactGeometry.h), so its
//     frame on Ground has x = -n and origin offset n;
//   - without contact.pairs every body surface joins one clique (surfaces in
//     a clique never touch); to give spheres and bricks their own plane
//     material, each plane is one half-space per kind of shape present and,
//     when both kinds are (so no pairs), the spheres' half-space joins the
//     bricks' clique and the bricks' the spheres' (surfaces on one body
//     never touch, so the half-spaces do not meet each other);
//   - a 2-D scene's shapes: a disc is the sphere of its radius (the planar
//     mobilizer keeps it in the plane; the contact is the same), a box the
//     brick of its half extents and z half extent equal to its x one (its
//     contacting face's vertices pair off at z = +-h_z: the forces'
//     out-of-plane moments cancel).
#include "simbody_contacts.h"

#include <cmath>
#include <cstdio>

namespace sb_simbody {

namespace {

using SimTK::Rotation;
using SimTK::Transform;
using SimTK::Vec3;

const char *collider_name(sb_collider_type t)
{
    return t == SB_COLLIDER_SPHERE ? "a sphere collider" : t == SB_COLLIDER_BOX ? "a box collider" : "a plane";
}

// The Hunt-Crossley dissipation for the scene's restitution (0 or 1).
double dissipation(const sb_scene &s) { return s.contact.restitution >= 1.0 ? 0.0 : kDissipationForRestitution0; }

// One surface's material, so that a pair of equal ones combines to the
// pair's brick stiffness kBrickStiffness (series: k = k1 k2/(k1 + k2), so
// each 2 k) or, for Hertz, to the pair's modulus kSphereModulus
// (E = (E1^(2/3)/2)^(3/2), so each 2^(3/2) E); c and mu combine to themselves.
SimTK::ContactMaterial material(const sb_scene &s, bool hertz)
{
    const double each = hertz ? std::pow(2.0, 1.5) * kSphereModulus : 2.0 * kBrickStiffness;
    const double mu = s.contact.friction;
    return SimTK::ContactMaterial(each, dissipation(s), mu, mu, 0.0);
}

}  // namespace

bool scene_has_contacts(const sb_scene &s) { return s.collider_count > 0 || s.contact.pairs; }

sb_status check_contacts(const sb_scene &s, const char *method, char *err, size_t err_size)
{
    if (!scene_has_contacts(s))
        return SB_OK;
    for (size_t k = 0; k < s.collider_count; ++k)
        if (s.colliders[k].type != SB_COLLIDER_PLANE) {
            std::snprintf(err, err_size,
                          "method %s cannot express collider %zu: %s (Simbody's compliant contact here has planes "
                          "only)",
                          method, k, collider_name(s.colliders[k].type));
            return SB_ERR_UNSUPPORTED;
        }
    const double e = s.contact.restitution;
    if (e != 0.0 && e != 1.0) {
        std::snprintf(err, err_size,
                      "method %s cannot express restitution %g: Simbody's Hunt-Crossley restitution depends on the "
                      "impact speed (e ~ 1 - (2/3) c v); only e = 0 (c = %g s/m) and e = 1 (c = 0) map",
                      method, e, kDissipationForRestitution0);
        return SB_ERR_UNSUPPORTED;
    }
    size_t shaped = 0, boxes = 0;
    for (size_t i = 0; i < s.body_count; ++i) {
        const sb_shape_type t = s.bodies[i].shape.type;
        if (t == SB_SHAPE_CAPSULE) {
            std::snprintf(err, err_size,
                          "method %s cannot express body %zu: a capsule (Simbody has no capsule contact geometry)",
                          method, i);
            return SB_ERR_UNSUPPORTED;
        }
        shaped += t != SB_SHAPE_NONE;
        boxes += t == SB_SHAPE_BOX;
    }
    if (s.contact.pairs && boxes > 0 && shaped > 1) {
        for (size_t i = 0; i < s.body_count; ++i)
            if (s.bodies[i].shape.type == SB_SHAPE_BOX) {
                std::snprintf(err, err_size,
                              "method %s cannot express body %zu against the other bodies: a box (Simbody's "
                              "compliant contact has brick-half-space only, no brick-brick or brick-sphere contact)",
                              method, i);
                return SB_ERR_UNSUPPORTED;
            }
    }
    return SB_OK;
}

void add_contacts(const sb_scene &s, SimTK::MultibodySystem &system, SimTK::SimbodyMatterSubsystem &matter,
                  const BodyTree &tree, double transition_velocity, ContactSubsystems &out)
{
    if (!scene_has_contacts(s))
        return;
    out.tracker = std::make_unique<SimTK::ContactTrackerSubsystem>(system);
    out.compliant = std::make_unique<SimTK::CompliantContactSubsystem>(system, *out.tracker);
    out.compliant->setTransitionVelocity(transition_velocity);
    const SimTK::ContactCliqueId bodies = SimTK::ContactSurface::createNewContactClique();
    const SimTK::ContactCliqueId spheres = SimTK::ContactSurface::createNewContactClique();
    const SimTK::ContactCliqueId bricks = SimTK::ContactSurface::createNewContactClique();
    bool any_sphere = false, any_brick = false;
    for (size_t i = 0; i < s.body_count; ++i) {
        any_sphere = any_sphere || s.bodies[i].shape.type == SB_SHAPE_SPHERE;
        any_brick = any_brick || s.bodies[i].shape.type == SB_SHAPE_BOX;
    }
    // Both kinds: one half-space per kind, each in the other kind's clique
    // (both kinds means no pairs: check_contacts refuses a box among pairs).
    const bool both = any_sphere && any_brick;
    for (size_t i = 0; i < s.body_count; ++i) {
        const sb_shape &sh = s.bodies[i].shape;
        if (sh.type != SB_SHAPE_SPHERE && sh.type != SB_SHAPE_BOX)
            continue;  // no shape: it touches nothing (capsules are refused)
        const bool sphere = sh.type == SB_SHAPE_SPHERE;
        const double hz = s.dim == 2 ? sh.half_extents[0] : sh.half_extents[2];
        SimTK::ContactSurface surface =
            sphere ? SimTK::ContactSurface(SimTK::ContactGeometry::Sphere(sh.radius), material(s, true))
                   : SimTK::ContactSurface(
                         SimTK::ContactGeometry::Brick(Vec3(sh.half_extents[0], sh.half_extents[1], hz)),
                         material(s, false));
        if (both)
            surface.joinClique(sphere ? spheres : bricks);
        if (!s.contact.pairs)
            surface.joinClique(bodies);
        // The body frame is the scene's, origin at the centre of mass: the shape's centre.
        matter.updMobilizedBody(tree.mobilized[i]).updBody().addContactSurface(Transform(), surface);
    }
    SimTK::Body &ground = matter.Ground().updBody();
    for (size_t k = 0; k < s.collider_count; ++k) {
        const sb_collider &c = s.colliders[k];
        const Vec3 n(c.normal[0], c.normal[1], c.normal[2]);
        // x of the half-space's frame along -n: its solid x > 0 is n.x < offset.
        const Transform X_GH(Rotation(SimTK::UnitVec3(-n), SimTK::XAxis), c.offset * n);
        for (int kind = 0; kind < 2; ++kind) {
            const bool for_spheres = kind == 0;
            if (for_spheres ? !any_sphere : !any_brick)
                continue;
            SimTK::ContactSurface plane(SimTK::ContactGeometry::HalfSpace(), material(s, for_spheres));
            if (both)
                plane.joinClique(for_spheres ? bricks : spheres);  // it ignores the other kind
            ground.addContactSurface(X_GH, plane);
        }
    }
}

}  // namespace sb_simbody
