// Simbody 3.7: the scene's rigid bodies and joints (simbody_bodies.h).
//
// Mapping:
//   - a body is Body::Rigid(MassProperties(m, 0, I_B)): its frame is the
//     scene's body frame with the origin at the centre of mass, and I_B the
//     principal moments turned into that frame, I_B = R_BP diag(I) R_PB
//     (R_BP from the scene's inertia_frame);
//   - the mobilizers are a tree walked from Ground (reduced coordinates, so
//     no joint drifts and there is nothing to tune: no ERP, CFM, softness,
//     iterations or substeps). A hinge is a Pin, a ball a Ball; each joint's
//     frame J at t = 0 has its origin at the anchor and, for a hinge, its z
//     along the axis (a Pin turns about z of its frames). The inboard frame
//     F is J fixed in the parent (X_PF = X_WP^-1 X_WJ), the outboard frame
//     M is J fixed in the child (X_BM = X_WB^-1 X_WJ), so q = 0 (identity)
//     is the scene's start. A body no joint holds to the world is the root
//     of its own tree: a Free mobilizer on Ground (Planar in 2-D: turn
//     about z, slide in x and y), F = Ground's frame, M = the body frame;
//   - initial velocities: u fitted to each mobilizer's relative spatial
//     velocity V_FM (w_FM and the velocity of M's origin in F, both
//     expressed in F), computed from the scene's world velocities;
//   - Simbody's equations of motion are exact: the gyroscopic (velocity-
//     dependent) term is always in; there is no damping, angular-speed cap
//     or sleeping to switch off.
#include "simbody_bodies.h"

#include <cmath>
#include <cstdio>
#include <deque>
#include <string>

namespace sb_simbody {

namespace {

using SimTK::Rotation;
using SimTK::SpatialVec;
using SimTK::Transform;
using SimTK::Vec3;

Vec3 vec3(const double *x) { return Vec3(x[0], x[1], x[2]); }

// The scene body frame's pose in the world at t = 0.
Transform start_pose(const sb_scene &s, uint32_t i)
{
    if (i == SB_WORLD)
        return Transform();
    const sb_body &b = s.bodies[i];
    return Transform(Rotation(SimTK::Quaternion(b.q[0], b.q[1], b.q[2], b.q[3])), vec3(b.x));
}

Vec3 start_omega(const sb_scene &s, uint32_t i) { return i == SB_WORLD ? Vec3(0) : vec3(s.bodies[i].omega); }
Vec3 start_velocity(const sb_scene &s, uint32_t i) { return i == SB_WORLD ? Vec3(0) : vec3(s.bodies[i].v); }

// The joint's frame in the world at t = 0: origin at the anchor, z along a
// hinge's axis (any orthonormal completion: F and M share it).
Transform joint_frame(const sb_joint &j)
{
    if (j.type == SB_JOINT_HINGE)
        return Transform(Rotation(SimTK::UnitVec3(vec3(j.axis)), SimTK::ZAxis), vec3(j.anchor));
    return Transform(Rotation(), vec3(j.anchor));
}

const char *joint_name(const sb_joint &j) { return j.type == SB_JOINT_HINGE ? "hinge" : "ball"; }

// The body's mass properties in its own (the scene's) frame about its centre of mass.
SimTK::Body::Rigid rigid_body(const sb_body &b)
{
    const Rotation R_BP(SimTK::Quaternion(b.inertia_frame[0], b.inertia_frame[1], b.inertia_frame[2],
                                          b.inertia_frame[3]));
    // reexpress(R_FB) gives R_BF I_F R_FB: here F is the principal frame P.
    const SimTK::Inertia I_B = SimTK::Inertia(Vec3(b.inertia[0], b.inertia[1], b.inertia[2])).reexpress(~R_BP);
    return SimTK::Body::Rigid(SimTK::MassProperties(b.mass, Vec3(0), I_B));
}

}  // namespace

bool scene_has_bodies(const sb_scene &scene)
{
    return scene.struct_size >= sizeof(sb_scene) && scene.body_count > 0;
}

sb_status check_body_scene(const sb_scene &s, char *err, size_t err_size)
{
    const char *beside = s.particle_count ? "particles"
                         : s.spring_count ? "springs"
                         : s.drag > 0.0 ? "drag"
                                        : nullptr;
    if (beside) {
        std::snprintf(err, err_size,
                      "engine simbody maps a scene of rigid bodies and joints alone: no %s beside the bodies", beside);
        return SB_ERR_UNSUPPORTED;
    }
    // What the loader already checks, again for a scene built by hand.
    for (size_t k = 0; k < s.joint_count; ++k) {
        const sb_joint &j = s.joints[k];
        const bool b_ok = j.b == SB_WORLD || j.b < s.body_count;
        if (j.a >= s.body_count || !b_ok || j.a == j.b) {
            std::snprintf(err, err_size,
                          "joint %zu: expected two different bodies of %zu (b may be the world), got %u and %u", k,
                          s.body_count, j.a, j.b);
            return SB_ERR_INVALID;
        }
        if (j.type != SB_JOINT_HINGE && j.type != SB_JOINT_BALL) {
            std::snprintf(err, err_size, "joint %zu: expected a hinge or a ball, got type %d", k, (int)j.type);
            return SB_ERR_INVALID;
        }
        if (j.type == SB_JOINT_HINGE && !(vec3(j.axis).norm() > 0.0)) {
            std::snprintf(err, err_size, "joint %zu: expected a non-zero hinge axis", k);
            return SB_ERR_INVALID;
        }
    }
    return SB_OK;
}

sb_status build_bodies(const sb_scene &s, SimTK::SimbodyMatterSubsystem &matter, BodyTree &tree, char *err,
                       size_t err_size)
{
    const size_t n = s.body_count;
    tree.mobilized.assign(n, SimTK::MobilizedBodyIndex());
    tree.parent.assign(n, SB_WORLD);
    tree.joint.assign(n, -1);
    tree.last_q.resize(n);
    for (size_t i = 0; i < n; ++i) {
        const double *q = s.bodies[i].q;
        tree.last_q[i] = SimTK::Quaternion(q[0], q[1], q[2], q[3]);
    }
    std::vector<char> used(s.joint_count, 0);
    auto placed = [&](uint32_t i) { return i == SB_WORLD || tree.mobilized[i].isValid(); };
    // Breadth first from `root` (Ground, or a free body already placed):
    // every unused joint at a placed body places the body at its other end.
    auto walk = [&](uint32_t root) -> sb_status {
        std::deque<uint32_t> queue{root};
        while (!queue.empty()) {
            const uint32_t node = queue.front();
            queue.pop_front();
            for (size_t k = 0; k < s.joint_count; ++k) {
                const sb_joint &j = s.joints[k];
                if (used[k] || (j.a != node && j.b != node))
                    continue;
                used[k] = 1;
                const uint32_t child = j.a == node ? j.b : j.a;
                if (placed(child)) {
                    // Ground's joints are all taken first, so `child` is a body.
                    const std::string by =
                        tree.joint[child] < 0 ? "its free mobilizer" : "joint " + std::to_string(tree.joint[child]);
                    std::snprintf(err, err_size,
                                  "engine simbody cannot express joint %zu (%s): it closes a loop at body %u, already "
                                  "reached through %s, and Simbody's mobilizers form a tree",
                                  k, joint_name(j), child, by.c_str());
                    return SB_ERR_UNSUPPORTED;
                }
                SimTK::MobilizedBody &parent =
                    node == SB_WORLD ? matter.Ground() : matter.updMobilizedBody(tree.mobilized[node]);
                const Transform X_WJ = joint_frame(j);
                const Transform X_PF = ~start_pose(s, node) * X_WJ, X_BM = ~start_pose(s, child) * X_WJ;
                const SimTK::Body::Rigid body = rigid_body(s.bodies[child]);
                if (j.type == SB_JOINT_HINGE)
                    tree.mobilized[child] =
                        SimTK::MobilizedBody::Pin(parent, X_PF, body, X_BM).getMobilizedBodyIndex();
                else
                    tree.mobilized[child] =
                        SimTK::MobilizedBody::Ball(parent, X_PF, body, X_BM).getMobilizedBodyIndex();
                tree.parent[child] = node;
                tree.joint[child] = (int)k;
                queue.push_back(child);
            }
        }
        return SB_OK;
    };
    sb_status status = walk(SB_WORLD);
    for (uint32_t i = 0; status == SB_OK && i < n; ++i) {
        if (placed(i))
            continue;
        // The root of a tree no joint holds to the world: free on Ground.
        const SimTK::Body::Rigid body = rigid_body(s.bodies[i]);
        if (s.dim == 2)
            tree.mobilized[i] =
                SimTK::MobilizedBody::Planar(matter.Ground(), Transform(), body, Transform()).getMobilizedBodyIndex();
        else
            tree.mobilized[i] =
                SimTK::MobilizedBody::Free(matter.Ground(), Transform(), body, Transform()).getMobilizedBodyIndex();
        status = walk(i);
    }
    return status;
}

sb_status fit_initial_state(const sb_scene &s, const SimTK::MultibodySystem &system,
                            const SimTK::SimbodyMatterSubsystem &matter, const BodyTree &tree, SimTK::State &state,
                            char *err, size_t err_size)
{
    const size_t n = s.body_count;
    for (size_t i = 0; i < n; ++i) {
        const SimTK::MobilizedBody &mb = matter.getMobilizedBody(tree.mobilized[i]);
        const uint32_t p = tree.parent[i];
        const Transform &X_PF = mb.getDefaultInboardFrame(), &X_BM = mb.getDefaultOutboardFrame();
        const Transform X_WP = start_pose(s, p), X_WB = start_pose(s, (uint32_t)i);
        mb.setQToFitTransform(state, ~X_PF * ~X_WP * X_WB * X_BM);
    }
    system.realize(state, SimTK::Stage::Position);
    for (size_t i = 0; i < n; ++i) {
        const SimTK::MobilizedBody &mb = matter.getMobilizedBody(tree.mobilized[i]);
        const uint32_t p = tree.parent[i];
        const Transform X_WP = start_pose(s, p), X_WB = start_pose(s, (uint32_t)i);
        const Rotation R_WF = X_WP.R() * mb.getDefaultInboardFrame().R();
        const Vec3 p_M = X_WB * mb.getDefaultOutboardFrame().p();  // M's origin, world
        const Vec3 w_B = start_omega(s, (uint32_t)i), w_P = start_omega(s, p);
        // M's origin moving on the child, relative to the parent's point under it.
        const Vec3 v_M = start_velocity(s, (uint32_t)i) + w_B % (p_M - X_WB.p());
        const Vec3 v_P = start_velocity(s, p) + w_P % (p_M - X_WP.p());
        mb.setUToFitVelocity(state, SpatialVec(~R_WF * (w_B - w_P), ~R_WF * (v_M - v_P)));
    }
    system.realize(state, SimTK::Stage::Velocity);
    // The assembled start is the scene's: poses by construction (q = 0 at
    // the joints), velocities only where they fit the joints.
    for (size_t i = 0; i < n; ++i) {
        const SimTK::MobilizedBody &mb = matter.getMobilizedBody(tree.mobilized[i]);
        const sb_body &b = s.bodies[i];
        const Transform X_WB = start_pose(s, (uint32_t)i);
        const Transform &X = mb.getBodyTransform(state);
        const SpatialVec &V = mb.getBodyVelocity(state);
        const double dx = (X.p() - X_WB.p()).norm();
        const double da = std::fabs((~X_WB.R() * X.R()).convertRotationToAngleAxis()[0]);
        const double dw = (V[0] - vec3(b.omega)).norm(), dv = (V[1] - vec3(b.v)).norm();
        // 1e-9: round-off of the frames' products is 1e-16; the scenes give
        // their velocities to 16 digits, a velocity off its joint by more
        // than 1e-9 of its size is another motion.
        const double tol_w = 1e-9 * (1.0 + vec3(b.omega).norm()), tol_v = 1e-9 * (1.0 + vec3(b.v).norm());
        if (dx > 1e-9 || da > 1e-9 || dw > tol_w || dv > tol_v) {
            const int k = tree.joint[i];
            const std::string where = k < 0 ? std::string("its free mobilizer")
                                            : "its " + std::string(joint_name(s.joints[k])) + " (joint " +
                                                  std::to_string(k) + ")";
            std::snprintf(err, err_size,
                          "engine simbody cannot start body %zu as the scene does: its velocity does not fit %s "
                          "(off by %.3g rad/s and %.3g m/s; reduced coordinates start on their joints)",
                          i, where.c_str(), dw, dv);
            return SB_ERR_UNSUPPORTED;
        }
    }
    return SB_OK;
}

void read_bodies(const sb_scene &s, const SimTK::MultibodySystem &system, const SimTK::SimbodyMatterSubsystem &matter,
                 BodyTree &tree, const SimTK::State &state, sb_body_state *out)
{
    system.realize(state, SimTK::Stage::Velocity);
    for (size_t i = 0; i < s.body_count; ++i) {
        const SimTK::MobilizedBody &mb = matter.getMobilizedBody(tree.mobilized[i]);
        const Transform &X = mb.getBodyTransform(state);  // X_GB: the body frame, origin at the COM
        const SpatialVec &V = mb.getBodyVelocity(state);  // (w_GB, v of the COM), world
        SimTK::Quaternion q = X.R().convertRotationToQuaternion();
        // q and -q are one turn: keep the sign of the last one read, so a
        // spinning body's q is continuous.
        if (~q.asVec4() * tree.last_q[i].asVec4() < 0.0)
            q = SimTK::Quaternion(-q.asVec4());
        tree.last_q[i] = q;
        sb_body_state &o = out[i];
        for (int d = 0; d < 3; ++d) {
            o.x[d] = X.p()[d];
            o.v[d] = V[1][d];
            o.omega[d] = V[0][d];
        }
        for (int d = 0; d < 4; ++d)
            o.q[d] = q[d];
        if (s.dim == 2) {
            // A planar tree turns about z and moves in the plane; its
            // out-of-plane parts are round-off of the frames' products.
            const double c = std::hypot(o.q[0], o.q[3]);
            o.q[0] /= c;
            o.q[3] /= c;
            o.q[1] = o.q[2] = 0.0;
            o.x[2] = o.v[2] = o.omega[0] = o.omega[1] = 0.0;
        }
    }
}

}  // namespace sb_simbody
