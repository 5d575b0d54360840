// Bullet's rigid bodies in reduced coordinates: btMultiBodyDynamicsWorld
// with btMultiBody trees (Featherstone's articulated-body algorithm).
//
// Mapping: the scene's joints make a graph of the bodies and the world; the
// adapter walks it from the world, so whichever end of a joint is met first
// is the parent. The world's tree is one btMultiBody with a FIXED base at the
// origin (identity), its bodies links; every other connected set of bodies
// is a btMultiBody with a FREE base (its first body in scene order) and the
// rest links; a body with no joint is a free base with no links. A joint
// that closes a loop (two paths between the same bodies, or two to the
// world) is refused: btMultiBody takes trees only. A hinge is
// setupRevolute, a ball setupSpherical, each link's frame the body's
// principal frame, and the joint coordinate 0 the scene's configuration at
// t = 0:
//   rotParentToThis          = q_i^-1 q_p            (q: principal frame to world; the world's q_p = 1)
//   parentComToThisPivotOffset = q_p^-1 (anchor - x_p)  (parent frame)
//   thisPivotToThisComOffset   = q_i^-1 (x_i - anchor)  (this frame)
//   jointAxis                = q_i^-1 axis
// The joint rates come from the scene's world angular velocities:
//   hinge qdot = (w_i - w_p) . axis,   ball qdot = q_i^-1 (w_i - w_p) (this frame, as its motion subspace),
// so a scene whose linear velocities disagree with its joints is projected
// onto them (every shipped scene agrees).
// The step: solveExternalForces integrates the velocities with the explicit
// gyroscopic term (m_useGyroTerm, on), then stepPositionsMultiDof moves the
// positions with the new ones, the base's and each ball's rotation by the
// exponential map: symplectic Euler, on the probe the same numbers as
// btRigidBody with flag 2 (the core's symplectic_euler).
// Defaults made explicit: linear and angular damping 0 (btMultiBody's 0.04
// loses 84 % of E in 10 s on the probe), the coordinate-speed clamp
// m_maxCoordinateVelocity (100 rad/s or m/s per coordinate, applied by
// applyDeltaVeeMultiDof at every velocity update) and m_maxAppliedImpulse
// lifted, sleeping off. Hard-coded: beyond pi/4 rad a step a base or ball
// rotation saturates as btTransformUtil::integrateTransform's does
// (bullet_bodies.cpp), the velocities kept.
// Traps: finalizeMultiDof() before setBaseOmega / setJointVel (it sizes the
// velocity buffer: segfault otherwise); setWorldToBaseRot takes the world-
// to-base rotation, the inverse of the base's orientation.
//
// Contacts (issue 24), only in a scene with colliders or body pairs: each
// body's shape (collision_shape, bullet_bodies.cpp) on a
// btMultiBodyLinkCollider (the base's link -1), the planes static
// btRigidBody, sqrt(mu) and sqrt(e) on every surface, the solver settings
// of the btRigidBody methods (set_contact_solver) with these differences,
// read in btMultiBodyConstraintSolver (3.24) and measured (tests):
//   - friction rows along btPlaneSpace1(n)'s two FIXED tangents, never the
//     slip (the velocity-aligned code is commented out there): with
//     Bullet's one direction the other tangent has no friction at all (the
//     turned held box slid 20 m in 10 s, the ten-box stack fell), so the
//     method sets SOLVER_USE_2_FRICTION_DIRECTIONS; the pair is then
//     rescaled into mu j_n together (Bullet's implicit cone friction,
//     SOLVER_DISABLE_IMPLICIT_CONE_FRICTION unset), not clamped row by row
//     (which, set, gave the pyramid: 1.33 m/s^2 on the turned slope, its
//     path 0.195 rad off the fall line);
//   - no split impulse: every overlap is pushed out by Baumgarte (erp2 0.2)
//     in the velocity rows;
//   - one tree's bodies never collide with each other (self collision off).
#include "bullet_bodies.h"

#include <BulletDynamics/Featherstone/btMultiBody.h>
#include <BulletDynamics/Featherstone/btMultiBodyConstraintSolver.h>
#include <BulletDynamics/Featherstone/btMultiBodyDynamicsWorld.h>
#include <BulletDynamics/Featherstone/btMultiBodyLinkCollider.h>

#include <cmath>
#include <cstdio>
#include <deque>
#include <vector>

namespace sb_bullet {

namespace {

constexpr int kWorld = -1;  // the world as a node of the joint graph

/// One btMultiBody: its base (a scene body, or the fixed world) and its
/// links in parent-before-child order.
struct Tree {
    int base_body = kWorld;          // scene body index, or kWorld for the fixed base
    std::vector<int> link_body;      // scene body of each link
    std::vector<int> link_parent;    // parent node of each link (scene body, or kWorld)
    std::vector<size_t> link_joint;  // the scene joint that makes the link
    std::unique_ptr<btMultiBody> mb;
};

struct Place {
    size_t tree = 0;
    int link = -1;  // -1: the tree's base
};

class MultiBodyWorld final : public BodyWorld {
public:
    explicit MultiBodyWorld(const sb_scene *scene) : scene_(scene), dispatcher_(&configuration_) {}

    ~MultiBodyWorld() override
    {
        if (!world_)
            return;
        for (auto &c : colliders_)
            world_->removeCollisionObject(c.get());
        for (auto &b : statics_)
            world_->removeRigidBody(b.get());
        for (Tree &t : trees_)
            if (t.mb)
                world_->removeMultiBody(t.mb.get());
    }

    // Finds the trees; SB_ERR_UNSUPPORTED and the reason on a loop.
    sb_status plan(char *err, size_t err_size)
    {
        const size_t n = scene_->body_count, nj = scene_->joint_count;
        std::vector<std::vector<size_t>> touching(n);  // joints at each body
        std::vector<size_t> at_world;
        for (size_t j = 0; j < nj; ++j) {
            const sb_joint &jt = scene_->joints[j];
            touching[jt.a].push_back(j);
            if (jt.b == SB_WORLD)
                at_world.push_back(j);
            else
                touching[jt.b].push_back(j);
        }
        std::vector<bool> reached(n, false), used(nj, false);
        places_.assign(n, Place{});
        // Breadth first from `root` (kWorld or a body): each joint met from
        // an unused side adds the body on its other side as a link.
        auto grow = [&](Tree &t, int root) -> sb_status {
            std::deque<int> queue{root};
            while (!queue.empty()) {
                const int node = queue.front();
                queue.pop_front();
                const std::vector<size_t> &joints = node == kWorld ? at_world : touching[(size_t)node];
                for (size_t j : joints) {
                    if (used[j])
                        continue;
                    used[j] = true;
                    const sb_joint &jt = scene_->joints[j];
                    const int other = node == kWorld ? (int)jt.a
                                      : (int)jt.a == node ? (jt.b == SB_WORLD ? kWorld : (int)jt.b)
                                                          : (int)jt.a;
                    if (other == kWorld || reached[(size_t)other]) {
                        std::snprintf(err, err_size,
                                      "joints[%zu] closes a loop (its bodies are already joined through the other "
                                      "joints): btMultiBody takes trees only",
                                      j);
                        return SB_ERR_UNSUPPORTED;
                    }
                    reached[(size_t)other] = true;
                    places_[(size_t)other] = Place{trees_.size() - 1, (int)t.link_body.size()};
                    t.link_body.push_back(other);
                    t.link_parent.push_back(node);
                    t.link_joint.push_back(j);
                    queue.push_back(other);
                }
            }
            return SB_OK;
        };
        if (!at_world.empty()) {
            trees_.emplace_back();
            trees_.back().base_body = kWorld;
            if (const sb_status st = grow(trees_.back(), kWorld); st != SB_OK)
                return st;
        }
        for (size_t i = 0; i < n; ++i) {
            if (reached[i])
                continue;
            reached[i] = true;
            trees_.emplace_back();
            trees_.back().base_body = (int)i;
            places_[i] = Place{trees_.size() - 1, -1};
            if (const sb_status st = grow(trees_.back(), (int)i); st != SB_OK)
                return st;
        }
        return SB_OK;
    }

    void build()
    {
        contacts_ = scene_->collider_count > 0 || scene_->contact.pairs;
        if (contacts_) {
            configuration_.setPlaneConvexMultipointIterations(3, 3);  // as bullet_bodies.cpp's
            broadphase_ = std::make_unique<btDbvtBroadphase>();
        } else {
            broadphase_ = std::make_unique<btSimpleBroadphase>();
        }
        world_ = std::make_unique<btMultiBodyDynamicsWorld>(&dispatcher_, broadphase_.get(), &solver_, &configuration_);
        world_->setGravity(to_bt3(scene_->gravity));
        friction_ = std::sqrt(scene_->contact.friction);
        restitution_ = std::sqrt(scene_->contact.restitution);
        if (contacts_)
            set_contact_solver(world_->getSolverInfo(), 2, -0.04);
        for (Tree &t : trees_)
            build_tree(t);
        for (size_t c = 0; c < scene_->collider_count; ++c) {
            btTransform where;
            btRigidBody::btRigidBodyConstructionInfo ci(
                0.0, nullptr, collider_shape(scene_->colliders[c], scene_->dim, &shapes_, &where));
            ci.m_startWorldTransform = where;
            ci.m_friction = friction_;
            ci.m_restitution = restitution_;
            auto plane = std::make_unique<btRigidBody>(ci);
            world_->addRigidBody(plane.get(), kGroupStatic, kGroupBody);
            statics_.push_back(std::move(plane));
        }
    }

    sb_status step(double h, char *err, size_t err_size) override { return step_once(*world_, h, err, err_size); }

    // Each link's pose from the joint coordinates, as
    // btMultiBody::forwardKinematics composes it (without its scratch
    // buffers), and its velocity from compTreeLinkVelocities (link frames).
    void read(sb_body_state *out) const override
    {
        std::vector<btQuaternion> world_to_local;
        std::vector<btVector3> origin, omega, vel;
        for (const Tree &t : trees_) {
            const btMultiBody &mb = *t.mb;
            const int links = mb.getNumLinks();
            world_to_local.assign((size_t)links + 1, btQuaternion::getIdentity());
            origin.assign((size_t)links + 1, btVector3(0, 0, 0));
            omega.assign((size_t)links + 1, btVector3(0, 0, 0));
            vel.assign((size_t)links + 1, btVector3(0, 0, 0));
            world_to_local[0] = mb.getWorldToBaseRot();
            origin[0] = mb.getBasePos();
            for (int k = 0; k < links; ++k) {
                const size_t parent = (size_t)(mb.getParent(k) + 1);
                world_to_local[(size_t)k + 1] = mb.getParentToLocalRot(k) * world_to_local[parent];
                origin[(size_t)k + 1] =
                    origin[parent] + quatRotate(world_to_local[(size_t)k + 1].inverse(), mb.getRVector(k));
            }
            mb.compTreeLinkVelocities(omega.data(), vel.data());
            for (int k = -1; k < links; ++k) {
                const int body = k < 0 ? t.base_body : t.link_body[(size_t)k];
                if (body == kWorld)
                    continue;
                const size_t s = (size_t)(k + 1);
                const btQuaternion to_world = world_to_local[s].inverse();
                out[body] = to_body_state(scene_->bodies[body], origin[s], to_world, quatRotate(to_world, vel[s]),
                                          quatRotate(to_world, omega[s]));
            }
        }
    }

private:
    btQuaternion rotation_of(int node) const
    {
        return node == kWorld ? btQuaternion::getIdentity() : principal_rotation(scene_->bodies[node]);
    }
    btVector3 position_of(int node) const
    {
        return node == kWorld ? btVector3(0, 0, 0) : to_bt3(scene_->bodies[node].x);
    }
    btVector3 omega_of(int node) const
    {
        return node == kWorld ? btVector3(0, 0, 0) : to_bt3(scene_->bodies[node].omega);
    }

    void build_tree(Tree &t)
    {
        const bool fixed = t.base_body == kWorld;
        // A fixed base's mass and inertia are never used (its motion is zero).
        const btScalar base_mass = fixed ? 1.0 : scene_->bodies[t.base_body].mass;
        const btVector3 base_inertia = fixed ? btVector3(1, 1, 1) : to_bt3(scene_->bodies[t.base_body].inertia);
        t.mb = std::make_unique<btMultiBody>((int)t.link_body.size(), base_mass, base_inertia, fixed, false);
        btMultiBody &mb = *t.mb;
        mb.setBasePos(position_of(t.base_body));
        mb.setWorldToBaseRot(rotation_of(t.base_body).inverse());  // world to base: the inverse rotation
        for (size_t k = 0; k < t.link_body.size(); ++k) {
            const int i = t.link_body[k], p = t.link_parent[k];
            const sb_body &b = scene_->bodies[i];
            const sb_joint &jt = scene_->joints[t.link_joint[k]];
            const btQuaternion qi = rotation_of(i), qp = rotation_of(p);
            const btVector3 anchor = to_bt3(jt.anchor);
            const btQuaternion parent_to_this = qi.inverse() * qp;
            const btVector3 parent_com_to_pivot = quatRotate(qp.inverse(), anchor - position_of(p));
            const btVector3 pivot_to_com = quatRotate(qi.inverse(), to_bt3(b.x) - anchor);
            const int parent_link = p == kWorld || p == t.base_body ? -1 : places_[(size_t)p].link;
            if (jt.type == SB_JOINT_HINGE)
                mb.setupRevolute((int)k, b.mass, to_bt3(b.inertia), parent_link, parent_to_this,
                                 quatRotate(qi.inverse(), to_bt3(jt.axis)), parent_com_to_pivot, pivot_to_com, true);
            else
                mb.setupSpherical((int)k, b.mass, to_bt3(b.inertia), parent_link, parent_to_this,
                                  parent_com_to_pivot, pivot_to_com, true);
        }
        mb.finalizeMultiDof();  // before any velocity is set: it sizes the velocity buffer
        mb.setLinearDamping(0.0);
        mb.setAngularDamping(0.0);
        mb.setMaxCoordinateVelocity(BT_LARGE_FLOAT);
        mb.setMaxAppliedImpulse(BT_LARGE_FLOAT);
        mb.setCanSleep(false);
        mb.setHasSelfCollision(false);
        if (!fixed) {
            const sb_body &b = scene_->bodies[t.base_body];
            mb.setBaseVel(to_bt3(b.v));
            mb.setBaseOmega(to_bt3(b.omega));  // world frame
        }
        for (size_t k = 0; k < t.link_body.size(); ++k) {
            const int i = t.link_body[k], p = t.link_parent[k];
            const sb_joint &jt = scene_->joints[t.link_joint[k]];
            const btVector3 relative = omega_of(i) - omega_of(p);
            if (jt.type == SB_JOINT_HINGE) {
                mb.setJointVel((int)k, relative.dot(to_bt3(jt.axis)));
            } else {
                const btVector3 local = quatRotate(rotation_of(i).inverse(), relative);
                const double rate[3] = {local.x(), local.y(), local.z()};
                mb.setJointVelMultiDof((int)k, rate);
            }
        }
        world_->addMultiBody(t.mb.get(), 0, 0);
        if (!contacts_)
            return;
        // each body's shape on a btMultiBodyLinkCollider (link -1: the base);
        // one tree's links never collide with each other (self collision off)
        if (!fixed)
            mb.setBaseCollider(add_collider(mb, -1, t.base_body));
        for (size_t k = 0; k < t.link_body.size(); ++k)
            mb.getLink((int)k).m_collider = add_collider(mb, (int)k, t.link_body[k]);
    }

    btMultiBodyLinkCollider *add_collider(btMultiBody &mb, int link, int body)
    {
        const sb_body &b = scene_->bodies[body];
        btCollisionShape *shape = collision_shape(b, &shapes_);
        if (!shape)
            return nullptr;  // no shape: collides with nothing
        auto c = std::make_unique<btMultiBodyLinkCollider>(&mb, link);
        c->setCollisionShape(shape);
        c->setWorldTransform(btTransform(rotation_of(body), position_of(body)));
        c->setFriction(friction_);
        c->setRestitution(restitution_);
        c->setRollingFriction(0.0);
        c->setSpinningFriction(0.0);
        world_->addCollisionObject(c.get(), kGroupBody, kGroupStatic | (scene_->contact.pairs ? kGroupBody : 0));
        colliders_.push_back(std::move(c));
        return colliders_.back().get();
    }

    const sb_scene *scene_;
    btDefaultCollisionConfiguration configuration_;
    btCollisionDispatcher dispatcher_;
    std::unique_ptr<btBroadphaseInterface> broadphase_;
    btMultiBodyConstraintSolver solver_;
    std::unique_ptr<btMultiBodyDynamicsWorld> world_;
    bool contacts_ = false;
    btScalar friction_ = 0, restitution_ = 0;  // each surface's: sqrt(mu), sqrt(e)
    std::vector<std::unique_ptr<btCollisionShape>> shapes_;
    std::vector<std::unique_ptr<btMultiBodyLinkCollider>> colliders_;
    std::vector<std::unique_ptr<btRigidBody>> statics_;  // the planes
    std::vector<Tree> trees_;
    std::vector<Place> places_;  // where each scene body is
};

}  // namespace

sb_status create_multibody_world(const sb_scene *scene, std::unique_ptr<BodyWorld> *out, char *err,
                                 size_t err_size)
{
    auto w = std::make_unique<MultiBodyWorld>(scene);
    if (const sb_status st = w->plan(err, err_size); st != SB_OK)
        return st;
    w->build();
    *out = std::move(w);
    return SB_OK;
}

}  // namespace sb_bullet
