// Bullet 3.24 (double precision, bullet-float64) as a stepbench engine.
//
// Mapping of a scene:
//   - each free particle is a btRigidBody of the particle's mass with an
//     empty collision shape (no contacts exist yet in this adapter), its
//     rotation locked (angular factor 0), damping 0, deactivation off;
//     collision filtering group/mask 0, so the broad phase never pairs it;
//     pinned particles are static bodies (mass 0) at their positions;
//   - gravity is the world's; each call is stepSimulation(h, 1, h): exactly
//     one internal step of h (Bullet's default fixed substep is 1/60 s);
//   - method `forces`: the adapter applies the scene's spring and drag
//     forces (computed as the core computes them) before every step and
//     Bullet integrates them: symplectic Euler;
//   - method `spring6dof`: each spring is a btGeneric6DofSpring2Constraint
//     with linear springs of stiffness k (N/m) and damping c on the three
//     world axes, equilibrium at the rest offset. Semantic difference: that
//     is three axis-aligned springs, not one spring along the line: exact
//     for motion along an axis-aligned spring, and for zero rest length; a
//     rotating spring with rest length is not reproduced. Drag is a force.
//   - option solver=si (sequential impulse, default) with iterations=N
//     (default 10), or solver=mlcp (btMLCPSolver with the Dantzig LCP
//     solver, a direct solve of the contact LCP); option ccd=on|off
//     (default off): swept-sphere continuous collision detection of each
//     particle (motion threshold and swept radius = its radius);
//   - contacts (only when the scene has colliders or sphere contacts): a
//     btDbvtBroadphase; each free particle a btSphereShape of its radius
//     (radius 0 cannot collide: skipped with that reason); plane, sphere
//     and box colliders static btStaticPlaneShape, btSphereShape, btBoxShape
//     (particles inside a sphere: skipped). Bullet multiplies the two
//     bodies' restitutions and frictions, so particles carry the scene's
//     values and colliders 1. For restitution as the scene means it: no
//     restitution velocity threshold (0.2 m/s by default), no warm
//     starting, no slop, no contact before touching (processing threshold
//     0), and every penetration resolved by split impulse (the default
//     splits only those deeper than 4 cm; shallower ones get a Baumgarte
//     push that adds energy: with it a ball with restitution 0.8 bounced
//     back to 99 % of its height). Pinned particles do not collide.
// Rigid bodies and joints (issue 23) are the body methods of
// bullet_bodies.cpp (btRigidBody: gyro_implicit_body, gyro_implicit_world,
// gyro_explicit, gyro_off) and bullet_multibody.cpp (btMultiBody:
// multibody); the particle methods refuse a scene with bodies, and a body
// method runs a scene of free particles (no bodies) as `forces` does. The
// body methods collide the bodies' shapes with planes and each other
// (issue 24; the mappings in bullet_bodies.cpp and bullet_multibody.cpp).
// Every entry point catches C++ exceptions at the extern "C" edge.
#include <btBulletDynamicsCommon.h>
#include <BulletDynamics/ConstraintSolver/btGeneric6DofSpring2Constraint.h>
#include <BulletDynamics/MLCPSolvers/btDantzigSolver.h>
#include <BulletDynamics/MLCPSolvers/btMLCPSolver.h>

#include <BulletCollision/BroadphaseCollision/btAxisSweep3.h>
#include <BulletCollision/Gimpact/btGImpactQuantizedBvh.h>
#include <BulletCollision/Gimpact/btGImpactShape.h>
#include <BulletCollision/BroadphaseCollision/btDbvt.h>
#include <BulletCollision/BroadphaseCollision/btDbvtBroadphase.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <new>
#include <vector>

extern "C" {
#include "adapter_common.h"
#include "stepbench/mesh.h"
}

#include "bullet_bodies.h"

namespace {

constexpr uint64_t kCaps = SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_SPRINGS | SB_CAP_SPRING_DAMPING | SB_CAP_DRAG |
                           SB_CAP_PINNED | SB_CAP_PLANE | SB_CAP_SPHERE_COLLIDER | SB_CAP_BOX_COLLIDER |
                           SB_CAP_SPHERE_CONTACTS | SB_CAP_RESTITUTION | SB_CAP_FRICTION;
constexpr int kGroupParticle = 1, kGroupStatic = 2;

const sb_method kMethods[] = {
    {"forces", "springs and drag as forces the adapter applies each step; Bullet integrates (symplectic Euler)", 1,
     kCaps},
    {"spring6dof",
     "springs as btGeneric6DofSpring2Constraint: k, c on three world axes (exact along an axis or at zero rest "
     "length only); drag as forces",
     1, kCaps},
};

}  // namespace

struct sb_instance {
    const sb_scene *scene = nullptr;
    bool use_constraints = false;
    btDefaultCollisionConfiguration configuration;
    std::unique_ptr<btCollisionDispatcher> dispatcher;
    std::unique_ptr<btBroadphaseInterface> broadphase;
    std::unique_ptr<btMLCPSolverInterface> lcp;  // solver=mlcp
    std::unique_ptr<btSequentialImpulseConstraintSolver> solver;
    std::unique_ptr<btDiscreteDynamicsWorld> world;
    btEmptyShape shape;
    std::vector<std::unique_ptr<btCollisionShape>> shapes;  // contact scenes: spheres, static shapes
    std::vector<std::unique_ptr<btRigidBody>> bodies;  // one per particle (static when pinned)
    std::vector<std::unique_ptr<btRigidBody>> statics;  // colliders
    std::vector<std::unique_ptr<btTypedConstraint>> constraints;
    std::vector<double> x, v, f;
    std::unique_ptr<sb_bullet::BodyWorld> body_world;  // a body method's scene of rigid bodies

    ~sb_instance()
    {
        if (world) {
            for (auto &c : constraints)
                world->removeConstraint(c.get());
            for (auto &b : bodies)
                world->removeRigidBody(b.get());
            for (auto &b : statics)
                world->removeRigidBody(b.get());
        }
    }
};

namespace {

void copy_error(char *err, size_t size, const char *what) { std::snprintf(err, size, "%s", what); }

sb_status create(const sb_scene *scene, const char *method, const sb_option *options, size_t option_count,
                 sb_instance **out, char *err, size_t err_size);

// A body method: what it cannot express is refused with the capability's
// name; a scene of bodies gets its body world, a scene of free particles
// (no bodies) runs as `forces` (the gyroscopic setting has nothing to act on).
// The part of `scene` its host filled in (struct_size); an ABI-1.2 host's
// scene has no bodies or joints, so they read as none.
sb_scene known_part(const sb_scene *scene)
{
    sb_scene known{};
    std::memcpy(&known, scene, scene->struct_size < sizeof known ? scene->struct_size : sizeof known);
    return known;
}

sb_status create_with_bodies(const sb_scene *full, const char *method, const sb_option *options,
                             size_t option_count, sb_instance **out, char *err, size_t err_size)
{
    const sb_scene known = known_part(full), *scene = &known;
    const uint64_t lacking = sb_scene_needs(scene) & ~sb_bullet::body_method_caps(method);
    if (lacking) {
        char names[256] = "";
        for (unsigned bit = 0; bit < SB_CAP_COUNT; ++bit)
            if (lacking & (1ull << bit)) {
                const size_t used = std::strlen(names);
                std::snprintf(names + used, sizeof names - used, "%s%s", used ? ", " : "", sb_capability_name(bit));
            }
        std::snprintf(err, err_size, "engine bullet, method %s cannot express: %s", method, names);
        return SB_ERR_UNSUPPORTED;
    }
    // springs, drag, sphere and box colliders are refused above by their capabilities
    if (scene->body_count > 0 && scene->particle_count > 0) {
        std::snprintf(err, err_size, "engine bullet, method %s: no particles beside rigid bodies yet", method);
        return SB_ERR_UNSUPPORTED;
    }
    if (const sb_status st = sb_bullet::check_body_options(method, options, option_count, err, err_size); st != SB_OK)
        return st;
    if (scene->body_count == 0)
        return create(full, "forces", nullptr, 0, out, err, err_size);
    auto inst = std::make_unique<sb_instance>();
    inst->scene = full;  // the host keeps it alive; known is a copy on this stack
    if (const sb_status st = sb_bullet::create_body_world(full, method, options, option_count, &inst->body_world,
                                                          err, err_size);
        st != SB_OK)
        return st;
    *out = inst.release();
    return SB_OK;
}

sb_status create(const sb_scene *scene, const char *method, const sb_option *options, size_t option_count,
                 sb_instance **out, char *err, size_t err_size)
{
    *out = nullptr;
    if (sb_bullet::is_body_method(method))
        return create_with_bodies(scene, method, options, option_count, out, err, err_size);
    const bool constraints = std::strcmp(method, "spring6dof") == 0;
    if (!constraints && std::strcmp(method, "forces") != 0) {
        std::snprintf(err, err_size, "engine bullet has no method \"%s\"", method);
        return SB_ERR_INVALID;
    }
    if (known_part(scene).body_count > 0) {
        std::snprintf(err, err_size,
                      "engine bullet, method %s steps particles: rigid bodies take gyro_implicit_body, "
                      "gyro_implicit_world, gyro_explicit, gyro_off or multibody",
                      method);
        return SB_ERR_UNSUPPORTED;
    }
    int iterations = 10;
    bool mlcp = false, ccd = false;
    for (size_t i = 0; i < option_count; ++i) {
        const sb_option &o = options[i];
        if (std::strcmp(o.name, "solver") == 0) {
            if (std::strcmp(o.value, "si") != 0 && std::strcmp(o.value, "mlcp") != 0) {
                std::snprintf(err, err_size, "option solver: expected si or mlcp, got \"%s\"", o.value);
                return SB_ERR_INVALID;
            }
            mlcp = o.value[0] == 'm';
        } else if (std::strcmp(o.name, "iterations") == 0) {
            if (sb_adapter_option_count(&o, &iterations, err, err_size) != 0)
                return SB_ERR_INVALID;
        } else if (std::strcmp(o.name, "ccd") == 0) {
            int on = 0;
            if (sb_adapter_option_on_off(&o, &on, err, err_size) != 0)
                return SB_ERR_INVALID;
            ccd = on != 0;
        } else {
            std::snprintf(err, err_size, "method %s has no option \"%s\" (options: solver, iterations, ccd)", method,
                          o.name);
            return SB_ERR_INVALID;
        }
    }
    const bool contacts = scene->collider_count > 0 || scene->contact.pairs;
    for (size_t c = 0; c < scene->collider_count; ++c) {
        if (scene->colliders[c].type == SB_COLLIDER_SPHERE && scene->colliders[c].inside) {
            std::snprintf(err, err_size, "engine bullet cannot express colliders[%zu]: particles inside a sphere", c);
            return SB_ERR_UNSUPPORTED;
        }
    }
    for (size_t i = 0; contacts && i < scene->particle_count; ++i) {
        if (!scene->particles[i].fixed && !(scene->particles[i].radius > 0.0)) {
            std::snprintf(err, err_size, "engine bullet cannot collide particles[%zu]: radius 0 (a point has no shape)",
                          i);
            return SB_ERR_UNSUPPORTED;
        }
    }
    auto inst = std::make_unique<sb_instance>();
    inst->scene = scene;
    inst->use_constraints = constraints;
    inst->dispatcher = std::make_unique<btCollisionDispatcher>(&inst->configuration);
    // The world needs a broad phase object; without contacts every body is
    // filtered out of collisions (group and mask 0) and it never finds a pair.
    if (contacts)
        inst->broadphase = std::make_unique<btDbvtBroadphase>();
    else
        inst->broadphase = std::make_unique<btSimpleBroadphase>();
    if (mlcp) {
        inst->lcp = std::make_unique<btDantzigSolver>();
        inst->solver = std::make_unique<btMLCPSolver>(inst->lcp.get());
    } else {
        inst->solver = std::make_unique<btSequentialImpulseConstraintSolver>();
    }
    inst->world = std::make_unique<btDiscreteDynamicsWorld>(inst->dispatcher.get(), inst->broadphase.get(),
                                                            inst->solver.get(), &inst->configuration);
    inst->world->setGravity(btVector3(scene->gravity[0], scene->gravity[1], scene->gravity[2]));
    btContactSolverInfo &solver_info = inst->world->getSolverInfo();
    solver_info.m_numIterations = iterations;
    solver_info.m_restitutionVelocityThreshold = 0.0;
    solver_info.m_warmstartingFactor = 0.0;
    solver_info.m_linearSlop = 0.0;
    solver_info.m_splitImpulse = 1;
    solver_info.m_splitImpulsePenetrationThreshold = 0.0;
    const size_t n = scene->particle_count, dof = n * (size_t)scene->dim;
    inst->x.assign(dof, 0.0);
    inst->v.assign(dof, 0.0);
    inst->f.assign(dof, 0.0);
    for (size_t i = 0; i < n; ++i) {
        const sb_particle &p = scene->particles[i];
        const btScalar mass = p.fixed ? 0.0 : p.mass;
        btTransform start;
        start.setIdentity();
        start.setOrigin(btVector3(p.x[0], p.x[1], p.x[2]));
        // Inertia (1,1,1): never used, rotation is locked below.
        btCollisionShape *shape = &inst->shape;
        if (contacts && !p.fixed) {
            inst->shapes.push_back(std::make_unique<btSphereShape>(p.radius));
            shape = inst->shapes.back().get();
        }
        btRigidBody::btRigidBodyConstructionInfo info(mass, nullptr, shape,
                                                      p.fixed ? btVector3(0, 0, 0) : btVector3(1, 1, 1));
        info.m_restitution = scene->contact.restitution;
        info.m_friction = scene->contact.friction;
        info.m_startWorldTransform = start;
        info.m_linearDamping = 0.0;
        info.m_angularDamping = 0.0;
        auto body = std::make_unique<btRigidBody>(info);
        body->setAngularFactor(0.0);
        if (scene->dim == 2)
            body->setLinearFactor(btVector3(1, 1, 0));  // constrained to the x-y plane
        if (!p.fixed) {
            body->setLinearVelocity(btVector3(p.v[0], p.v[1], p.v[2]));
            body->setActivationState(DISABLE_DEACTIVATION);
            body->setSleepingThresholds(0.0, 0.0);
        }
        body->setContactProcessingThreshold(0.0);
        if (ccd && contacts && !p.fixed) {
            // Swept-sphere CCD: a step longer than the radius is swept
            // against static bodies and stopped at the first hit.
            body->setCcdMotionThreshold(p.radius);
            body->setCcdSweptSphereRadius(p.radius);
        }
        if (contacts && !p.fixed)
            inst->world->addRigidBody(body.get(), kGroupParticle,
                                      kGroupStatic | (scene->contact.pairs ? kGroupParticle : 0));
        else
            inst->world->addRigidBody(body.get(), 0, 0);
        inst->bodies.push_back(std::move(body));
    }
    for (size_t c = 0; c < scene->collider_count; ++c) {
        btTransform where;
        btRigidBody::btRigidBodyConstructionInfo info(
            0.0, nullptr, sb_bullet::collider_shape(scene->colliders[c], scene->dim, &inst->shapes, &where));
        info.m_startWorldTransform = where;
        info.m_restitution = 1.0;  // times the particle's: the scene's value
        info.m_friction = 1.0;
        auto body = std::make_unique<btRigidBody>(info);
        body->setContactProcessingThreshold(0.0);
        inst->world->addRigidBody(body.get(), kGroupStatic, kGroupParticle);
        inst->statics.push_back(std::move(body));
    }
    if (constraints) {
        for (size_t k = 0; k < scene->spring_count; ++k) {
            const sb_spring &sp = scene->springs[k];
            btRigidBody &a = *inst->bodies[sp.a], &b = *inst->bodies[sp.b];
            // Frames at both bodies' centres, world-aligned (rotation is
            // locked): the constraint's linear coordinate is x_b - x_a per
            // axis, and its equilibrium the rest offset along the initial
            // direction.
            btTransform frame;
            frame.setIdentity();
            auto c = std::make_unique<btGeneric6DofSpring2Constraint>(a, b, frame, frame);
            const sb_particle &pa = scene->particles[sp.a], &pb = scene->particles[sp.b];
            const btVector3 d(pb.x[0] - pa.x[0], pb.x[1] - pa.x[1], pb.x[2] - pa.x[2]);
            const btScalar len = d.length();
            const btVector3 rest = len > 0 ? d * (sp.rest / len) : btVector3(0, 0, 0);
            for (int axis = 0; axis < 6; ++axis)
                c->setLimit(axis, 1, -1);  // lower > upper: free
            for (int axis = 0; axis < 3; ++axis) {
                c->enableSpring(axis, true);
                c->setStiffness(axis, sp.k);
                c->setDamping(axis, sp.damping);
                c->setEquilibriumPoint(axis, rest[axis]);
            }
            inst->world->addConstraint(c.get(), true);
            inst->constraints.push_back(std::move(c));
        }
    }
    *out = inst.release();
    return SB_OK;
}

sb_status read_state(sb_instance *inst, double *positions, double *velocities)
{
    const size_t dim = (size_t)inst->scene->dim;
    for (size_t i = 0; i < inst->bodies.size(); ++i) {
        const btVector3 &p = inst->bodies[i]->getCenterOfMassPosition();
        const btVector3 &v = inst->bodies[i]->getLinearVelocity();
        for (size_t d = 0; d < dim; ++d) {
            if (positions)
                positions[i * dim + d] = p[(int)d];
            if (velocities)
                velocities[i * dim + d] = v[(int)d];
        }
    }
    return SB_OK;
}

sb_status step(sb_instance *inst, double h, char *err, size_t err_size)
{
    if (inst->body_world)
        return inst->body_world->step(h, err, err_size);
    const sb_scene *s = inst->scene;
    const size_t dim = (size_t)s->dim;
    if (s->drag > 0.0 || (!inst->use_constraints && s->spring_count > 0)) {
        read_state(inst, inst->x.data(), inst->v.data());
        if (inst->use_constraints) {
            for (size_t i = 0; i < inst->f.size(); ++i)
                inst->f[i] = s->particles[i / dim].fixed ? 0.0 : -s->drag * inst->v[i];
        } else {
            sb_adapter_scene_forces(s, inst->x.data(), inst->v.data(), inst->f.data());
        }
        for (size_t i = 0; i < inst->bodies.size(); ++i) {
            if (s->particles[i].fixed)
                continue;
            const double *f = &inst->f[i * dim];
            inst->bodies[i]->applyCentralForce(btVector3(f[0], f[1], dim == 3 ? f[2] : 0.0));
        }
    }
    return sb_bullet::step_once(*inst->world, h, err, err_size);
}

// ---- pair queries (ABI 1.1) ---------------------------------------------
// Bullet's broad phases report candidate pairs whose boxes overlap; the
// exact sphere test (the core's arithmetic) filters them.
const sb_method kPairMethods[] = {
    {"dbvt", "btDbvt built by insertion (as btDbvtBroadphase does), then collideTT over itself", 0,
     SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_PAIR_QUERY},
    {"dbvt_optimized", "btDbvt built by insertion, optimizeTopDown (counted in the build), then collideTT", 0,
     SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_PAIR_QUERY},
    {"dbvt_broadphase", "btDbvtBroadphase, deferred: proxies created, then calculateOverlappingPairs", 0,
     SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_PAIR_QUERY},
    {"axis_sweep", "bt32BitAxisSweep3 (sweep and prune, ray accelerator off) over the set's box", 0,
     SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_PAIR_QUERY},
};

btVector3 centre_of(const double *c, int dim, size_t i)
{
    return btVector3(c[i * (size_t)dim], c[i * (size_t)dim + 1], dim == 3 ? c[i * (size_t)dim + 2] : 0.0);
}

struct Filter {
    const double *c, *r;
    int dim;
    sb_pair_output *out;
    double candidates = 0;
    bool failed = false;
    void candidate(uint32_t i, uint32_t j)
    {
        candidates += 1;
        if (sb_adapter_spheres_overlap(c, r, dim, i, j) && sb_adapter_push_pair(out, i, j) != 0)
            failed = true;
    }
};

struct DbvtCollide : btDbvt::ICollide {
    Filter *filter;
    void Process(const btDbvtNode *a, const btDbvtNode *b) override
    {
        filter->candidate((uint32_t)(uintptr_t)a->data, (uint32_t)(uintptr_t)b->data);
    }
};

sb_status pairs(const char *method, size_t n, int dim, const double *c, const double *r, sb_pair_output *out,
                char *err, size_t err_size)
{
    Filter filter{c, r, dim, out};
    const uint64_t t0 = sb_adapter_now_ns();
    uint64_t t1 = t0, t2 = t0;
    if (std::strcmp(method, "dbvt") == 0 || std::strcmp(method, "dbvt_optimized") == 0) {
        btDbvt tree;
        for (size_t i = 0; i < n; ++i) {
            const btVector3 centre = centre_of(c, dim, i), half(r[i], r[i], r[i]);
            tree.insert(btDbvtVolume::FromMM(centre - half, centre + half), (void *)(uintptr_t)i);
        }
        if (method[4] == '_' && n > 0)
            tree.optimizeTopDown();
        t1 = sb_adapter_now_ns();
        DbvtCollide collide;
        collide.filter = &filter;
        if (tree.m_root)
            tree.collideTT(tree.m_root, tree.m_root, collide);
        t2 = sb_adapter_now_ns();
    } else if (std::strcmp(method, "dbvt_broadphase") == 0 || std::strcmp(method, "axis_sweep") == 0) {
        const bool sweep = method[0] == 'a';
        btVector3 lo(BT_LARGE_FLOAT, BT_LARGE_FLOAT, BT_LARGE_FLOAT), hi(-BT_LARGE_FLOAT, -BT_LARGE_FLOAT, -BT_LARGE_FLOAT);
        for (size_t i = 0; i < n; ++i) {
            const btVector3 centre = centre_of(c, dim, i), half(r[i], r[i], r[i]);
            lo.setMin(centre - half);
            hi.setMax(centre + half);
        }
        if (n == 0)
            lo = hi = btVector3(0, 0, 0);
        std::unique_ptr<btBroadphaseInterface> broadphase;
        if (sweep)
            broadphase = std::make_unique<bt32BitAxisSweep3>(lo - btVector3(1, 1, 1), hi + btVector3(1, 1, 1),
                                                             (unsigned)(n + 2), nullptr, true);
        else
            broadphase = std::make_unique<btDbvtBroadphase>();
        btDefaultCollisionConfiguration configuration;
        btCollisionDispatcher dispatcher(&configuration);
        std::vector<btBroadphaseProxy *> proxies(n);
        for (size_t i = 0; i < n; ++i) {
            const btVector3 centre = centre_of(c, dim, i), half(r[i], r[i], r[i]);
            proxies[i] = broadphase->createProxy(centre - half, centre + half, SPHERE_SHAPE_PROXYTYPE,
                                                 (void *)(uintptr_t)i, 1, 1, &dispatcher);
        }
        t1 = sb_adapter_now_ns();
        broadphase->calculateOverlappingPairs(&dispatcher);
        btOverlappingPairCache *cache = broadphase->getOverlappingPairCache();
        const int count = cache->getNumOverlappingPairs();
        btBroadphasePair *array = cache->getOverlappingPairArrayPtr();
        for (int k = 0; k < count; ++k)
            filter.candidate((uint32_t)(uintptr_t)array[k].m_pProxy0->m_clientObject,
                             (uint32_t)(uintptr_t)array[k].m_pProxy1->m_clientObject);
        t2 = sb_adapter_now_ns();
        // btDbvtBroadphase's destructor does not free its proxies.
        for (btBroadphaseProxy *p : proxies)
            broadphase->destroyProxy(p, &dispatcher);
    } else {
        std::snprintf(err, err_size, "engine bullet has no pair method \"%s\" (dbvt, dbvt_optimized, dbvt_broadphase, axis_sweep)",
                      method);
        return SB_ERR_INVALID;
    }
    return sb_adapter_pairs_done(out, n, filter.failed, t0, t1, t2, filter.candidates, err, err_size);
}

// ---- mesh queries (ABI 1.2) ----------------------------------------------
// Each mesh a btGImpactMeshShape; btGImpactQuantizedBvh::find_collision
// gives the triangle pairs whose (quantised, margin-grown) boxes overlap,
// and the exact triangle test filters them, so the answer is the same set
// as the core's.
const sb_method kMeshMethods[] = {
    {"gimpact", "btGImpactMeshShape boxes (GImpact quantized BVH find_collision), exact triangle test on candidates",
     0, SB_CAP_DIM3},
};

struct GImpactMesh {
    std::vector<int> indices;
    std::vector<btScalar> vertices;
    std::unique_ptr<btTriangleIndexVertexArray> array;
    std::unique_ptr<btGImpactMeshShape> shape;
    explicit GImpactMesh(const sb_mesh_view &m)
        : indices(m.triangles, m.triangles + 3 * m.triangle_count), vertices(m.vertices, m.vertices + 3 * m.vertex_count)
    {
        array = std::make_unique<btTriangleIndexVertexArray>((int)m.triangle_count, indices.data(), 3 * (int)sizeof(int),
                                                             (int)m.vertex_count, vertices.data(),
                                                             3 * (int)sizeof(btScalar));
        shape = std::make_unique<btGImpactMeshShape>(array.get());
        shape->updateBound();
    }
    const btGImpactBoxSet *boxes() const { return shape->getMeshPart(0)->getBoxSet(); }
};

bool exact_triangles(const sb_mesh_view &a, size_t i, const sb_mesh_view &b, size_t j)
{
    const uint32_t *ta = a.triangles + 3 * i, *tb = b.triangles + 3 * j;
    return sb_triangles_intersect(a.vertices + 3 * (size_t)ta[0], a.vertices + 3 * (size_t)ta[1],
                                  a.vertices + 3 * (size_t)ta[2], b.vertices + 3 * (size_t)tb[0],
                                  b.vertices + 3 * (size_t)tb[1], b.vertices + 3 * (size_t)tb[2]) != 0;
}

sb_status mesh_pairs(const char *method, const sb_mesh_view *a, const sb_mesh_view *b, sb_pair_output *out,
                     char *err, size_t err_size)
{
    if (std::strcmp(method, "gimpact") != 0) {
        std::snprintf(err, err_size, "engine bullet has no mesh method \"%s\" (gimpact)", method);
        return SB_ERR_INVALID;
    }
    const uint64_t t0 = sb_adapter_now_ns();
    GImpactMesh ma(*a), mb(*b);
    const uint64_t t1 = sb_adapter_now_ns();
    btPairSet candidates;
    btTransform identity;
    identity.setIdentity();
    btGImpactQuantizedBvh::find_collision(ma.boxes(), identity, mb.boxes(), identity, candidates);
    for (int k = 0; k < candidates.size(); ++k) {
        const size_t i = (size_t)candidates[k].m_index1, j = (size_t)candidates[k].m_index2;
        if (!exact_triangles(*a, i, *b, j))
            continue;
        if (out->count == out->capacity && out->grow(out, out->capacity ? 2 * out->capacity : 1024) != 0) {
            std::snprintf(err, err_size, "out of memory for the triangle pairs");
            return SB_ERR_NOMEM;
        }
        out->pairs[2 * out->count] = (uint32_t)i;
        out->pairs[2 * out->count + 1] = (uint32_t)j;
        out->count++;
    }
    const uint64_t t2 = sb_adapter_now_ns();
    out->build_ns = t1 - t0;
    out->query_ns = t2 - t1;
    out->counter_count = 1;
    out->counters[0].name = "candidates";
    out->counters[0].value = candidates.size();
    return SB_OK;
}

}  // namespace

extern "C" {

static sb_status bullet_mesh_pairs(const char *method, const sb_mesh_view *a, const sb_mesh_view *b,
                                   sb_pair_output *out, char *err, size_t err_size)
{
    try {
        return mesh_pairs(method, a, b, out, err, err_size);
    } catch (...) {
        std::snprintf(err, err_size, "Bullet raised an exception in its GImpact query");
        return SB_ERR_INTERNAL;
    }
}

static sb_status bullet_pairs(const char *method, size_t n, int dim, const double *centers, const double *radii,
                              sb_pair_output *out, char *err, size_t err_size)
{
    try {
        return pairs(method, n, dim, centers, radii, out, err, err_size);
    } catch (const std::bad_alloc &) {
        std::snprintf(err, err_size, "out of memory in Bullet's broad phase");
        return SB_ERR_NOMEM;
    } catch (...) {
        std::snprintf(err, err_size, "Bullet raised an exception in its broad phase");
        return SB_ERR_INTERNAL;
    }
}

static sb_status bullet_create(const sb_scene *scene, const char *method, const sb_option *options,
                               size_t option_count, sb_instance **out, char *err, size_t err_size)
{
    try {
        return create(scene, method, options, option_count, out, err, err_size);
    } catch (const std::bad_alloc &) {
        copy_error(err, err_size, "out of memory in Bullet");
        return SB_ERR_NOMEM;
    } catch (...) {
        copy_error(err, err_size, "Bullet raised an exception while building the world");
        return SB_ERR_INTERNAL;
    }
}

static sb_status bullet_step(sb_instance *inst, double h, char *err, size_t err_size)
{
    try {
        return step(inst, h, err, err_size);
    } catch (...) {
        copy_error(err, err_size, "Bullet raised an exception in stepSimulation");
        return SB_ERR_INTERNAL;
    }
}

static sb_status bullet_read_state(sb_instance *inst, double *positions, double *velocities)
{
    try {
        return read_state(inst, positions, velocities);
    } catch (...) {
        return SB_ERR_INTERNAL;
    }
}

static sb_status bullet_read_bodies(sb_instance *inst, sb_body_state *out)
{
    try {
        if (inst->body_world)
            inst->body_world->read(out);
        return SB_OK;  // otherwise a particle scene: no bodies to copy
    } catch (...) {
        return SB_ERR_INTERNAL;
    }
}

static void bullet_destroy(sb_instance *inst)
{
    try {
        delete inst;
    } catch (...) {
    }
}

static char bullet_version[32];

// The particle methods, then the body methods (filled in at entry).
constexpr size_t kParticleMethodCount = sizeof kMethods / sizeof kMethods[0];
static sb_method bullet_methods[kParticleMethodCount + sb_bullet::kBodyMethodCount];

static sb_engine bullet_engine = {
    SB_ABI_MAJOR, SB_ABI_MINOR, (uint32_t)sizeof(sb_engine), "bullet", bullet_version,
    SB_PRECISION_DOUBLE, kCaps | sb_bullet::kBodyCaps, 0, bullet_methods,
    bullet_create, bullet_step, bullet_read_state, bullet_destroy, nullptr,
    (uint32_t)(sizeof kPairMethods / sizeof kPairMethods[0]), kPairMethods, bullet_pairs,
    (uint32_t)(sizeof kMeshMethods / sizeof kMeshMethods[0]), kMeshMethods, bullet_mesh_pairs, bullet_read_bodies};

SB_PLUGIN_EXPORT const sb_engine *sb_plugin_entry(uint32_t, uint32_t)
{
    size_t count = 0;
    for (size_t i = 0; i < kParticleMethodCount; ++i)
        bullet_methods[count++] = kMethods[i];
    for (size_t i = 0; i < sb_bullet::kBodyMethodCount; ++i)
        bullet_methods[count++] = sb_bullet::kBodyMethods[i];
    bullet_engine.method_count = (uint32_t)count;
    const int v = btGetVersion();  // e.g. 324
    std::snprintf(bullet_version, sizeof bullet_version, "%d.%02d", v / 100, v % 100);
    // btScalar is double here (BT_USE_DOUBLE_PRECISION from bullet-float64).
    bullet_engine.precision = sizeof(btScalar) == sizeof(double) ? SB_PRECISION_DOUBLE : SB_PRECISION_FLOAT;
    return &bullet_engine;
}

}  // extern "C"
