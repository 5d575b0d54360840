// Box2D 2.4.1 (float, 2-D only) as a stepbench engine.
//
// Mapping of a scene (2-D scenes only; a 3-D scene is skipped, "2-D engine"):
//   - each free particle is a dynamic b2Body with fixed rotation and the
//     particle's mass set directly (no fixtures: no contacts exist yet in
//     this adapter); pinned particles are static bodies; sleeping is off,
//     damping 0;
//   - gravity is the world's; one world.Step(h, velocity_iterations,
//     position_iterations) per call (options, defaults 8 and 3); option
//     ccd=on|off: Box2D's continuous collision (time of impact against
//     static bodies), on by default as in Box2D;
//   - method `forces`: the adapter applies the scene's spring and drag
//     forces (computed in double as the core computes them) before every
//     step and Box2D integrates them: symplectic Euler, in float;
//   - method `distance_joint`: each spring is a b2DistanceJoint with
//     stiffness k (N/m), damping c (N s/m), length = rest and its length
//     limits widened to [0, FLT_MAX] so it is a spring, not a rod. Box2D
//     clamps the length to at least b2_linearSlop (5 mm): a zero rest
//     length cannot be expressed and is skipped with that reason. Drag is a
//     force.
//   - contacts (only when the scene has colliders or sphere contacts): each
//     free particle a circle fixture of its radius (radius 0 cannot collide:
//     skipped); a plane collider a long static edge, a box a static
//     polygon, a sphere a static circle (particles inside a sphere:
//     skipped). Polygons and edges carry a skin of b2_polygonRadius (1 cm)
//     in which they already collide; the adapter moves edges and shrinks
//     boxes by that skin, so the surface is where the scene puts it.
//     Box2D takes the larger restitution and the geometric mean of the
//     frictions, so particles carry the scene's restitution and friction,
//     colliders restitution 0 and the scene's friction; the restitution
//     threshold (1 m/s by default) is 0 on every fixture.
// Rigid bodies (method revolute_joint): box2d_bodies.cpp maps the scene's
// bodies, hinges and their contacts with planes and each other (its header
// comment has the mapping); on a scene of
// particles alone revolute_joint is the `forces` mapping (no springs).
// Limits that remain: float state (about 7 digits), and Box2D caps a body's
// translation at b2_maxTranslation = 2 m per step (it scales the velocity
// down beyond that).
#include <box2d/box2d.h>

#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <new>
#include <vector>

#include "box2d_bodies.h"

extern "C" {
#include "adapter_common.h"
}

namespace {

constexpr uint64_t kCaps = SB_CAP_DIM2 | SB_CAP_SPRINGS | SB_CAP_SPRING_DAMPING | SB_CAP_DRAG | SB_CAP_PINNED |
                           SB_CAP_PLANE | SB_CAP_SPHERE_COLLIDER | SB_CAP_BOX_COLLIDER | SB_CAP_SPHERE_CONTACTS |
                           SB_CAP_RESTITUTION | SB_CAP_FRICTION;
constexpr uint16 kCategoryParticle = 1, kCategoryStatic = 2;
// Half the length of the edge standing for a plane: long enough for any
// scene here, short enough for float (1e3 m keeps 0.1 mm resolution).
constexpr float kPlaneHalfLength = 1000.0f;

// revolute_joint: bodies and hinges, and their contacts (planes, body pairs)
constexpr uint64_t kRevoluteCaps = SB_CAP_DIM2 | SB_CAP_RIGID_BODIES | SB_CAP_HINGE_JOINTS;
constexpr uint64_t kBodyContactCaps = SB_CAP_PLANE | SB_CAP_SPHERE_CONTACTS | SB_CAP_FRICTION | SB_CAP_RESTITUTION;

const sb_method kMethods[] = {
    {"forces", "springs and drag as forces the adapter applies each step; Box2D integrates (symplectic Euler, float)",
     1, kCaps},
    {"distance_joint",
     "springs as b2DistanceJoint (stiffness N/m, damping N s/m, length limits widened; rest >= 5 mm); drag as forces",
     1, kCaps},
    {"revolute_joint",
     "bodies as b2Body (mass data at the centre), hinges as b2RevoluteJoint; symplectic Euler + position iterations "
     "(velocity_iterations=8, position_iterations=3), float, sleep off, damping 0, <= pi/2 rad and 2 m a step (hard-coded); "
     "contacts: circle, box and capsule (box + 2 circles) fixtures with the 1 cm polygon skin taken off, a plane a "
     "2000 m two-sided edge; every fixture mu and e (sqrt and max combine), restitutionThreshold 0 (default 1 m/s), "
     "Coulomb friction per manifold point, penetration by position iterations (baumgarte 0.2, linearSlop 5 mm "
     "overlap tolerated, hard-coded), warm starting on, CCD off",
     1, kRevoluteCaps | kBodyContactCaps},
};

}  // namespace

struct sb_instance {
    const sb_scene *scene = nullptr;
    bool use_joints = false;
    int velocity_iterations = 8, position_iterations = 3;
    std::unique_ptr<b2World> world;
    bool continuous = true;  // option ccd
    std::vector<b2Body *> bodies;  // owned by the world
    std::vector<double> x, v, f;
    double capped_steps = 0;  // steps in which a body moved more than b2_maxTranslation
    Box2dBodies *rigid = nullptr;  // method revolute_joint on a scene of bodies
    ~sb_instance() { box2d_bodies_destroy(rigid); }
};

namespace {

sb_status create(const sb_scene *scene, const char *method, const sb_option *options, size_t option_count,
                 sb_instance **out, char *err, size_t err_size)
{
    *out = nullptr;
    const bool joints = std::strcmp(method, "distance_joint") == 0;
    const bool revolute = std::strcmp(method, "revolute_joint") == 0;
    if (!joints && !revolute && std::strcmp(method, "forces") != 0) {
        std::snprintf(err, err_size, "engine box2d has no method \"%s\"", method);
        return SB_ERR_INVALID;
    }
    if (box2d_scene_body_count(scene) > 0) {
        if (!revolute) {
            std::snprintf(err, err_size, "method %s has no rigid bodies (method revolute_joint has)", method);
            return SB_ERR_UNSUPPORTED;
        }
        auto inst = std::make_unique<sb_instance>();
        inst->scene = scene;
        const sb_status st = box2d_bodies_create(scene, options, option_count, &inst->rigid, err, err_size);
        if (st != SB_OK)
            return st;
        *out = inst.release();
        return SB_OK;
    }
    // revolute_joint on particles alone: the `forces` mapping, refusing
    // whatever its joint capabilities lack (springs, pins, contacts: its
    // contact capabilities are the bodies')
    const uint64_t lacking = revolute ? sb_scene_needs(scene) & ~kRevoluteCaps : 0;
    for (unsigned bit = 0; bit < SB_CAP_COUNT; ++bit) {
        if (lacking & (uint64_t(1) << bit)) {
            std::snprintf(err, err_size, "method revolute_joint cannot express %s (methods forces and distance_joint can)",
                          sb_capability_name(bit));
            return SB_ERR_UNSUPPORTED;
        }
    }
    if (scene->dim != 2) {
        std::snprintf(err, err_size, "engine box2d is a 2-D engine; the scene is %d-D", scene->dim);
        return SB_ERR_UNSUPPORTED;
    }
    auto inst = std::make_unique<sb_instance>();
    inst->scene = scene;
    inst->use_joints = joints;
    for (size_t i = 0; i < option_count; ++i) {
        const sb_option &o = options[i];
        if (std::strcmp(o.name, "velocity_iterations") == 0) {
            if (sb_adapter_option_count(&o, &inst->velocity_iterations, err, err_size) != 0)
                return SB_ERR_INVALID;
        } else if (std::strcmp(o.name, "position_iterations") == 0) {
            if (sb_adapter_option_count(&o, &inst->position_iterations, err, err_size) != 0)
                return SB_ERR_INVALID;
        } else if (std::strcmp(o.name, "ccd") == 0) {
            int on = 0;
            if (sb_adapter_option_on_off(&o, &on, err, err_size) != 0)
                return SB_ERR_INVALID;
            inst->continuous = on != 0;
        } else {
            std::snprintf(err, err_size,
                          "method %s has no option \"%s\" (options: velocity_iterations, position_iterations, ccd)",
                          method, o.name);
            return SB_ERR_INVALID;
        }
    }
    if (joints) {
        for (size_t k = 0; k < scene->spring_count; ++k) {
            if (scene->springs[k].rest < b2_linearSlop) {
                std::snprintf(err, err_size,
                              "method distance_joint cannot express springs[%zu]: rest length %g m is below Box2D's "
                              "minimum joint length b2_linearSlop = %g m",
                              k, scene->springs[k].rest, (double)b2_linearSlop);
                return SB_ERR_UNSUPPORTED;
            }
        }
    }
    const bool contacts = scene->collider_count > 0 || scene->contact.pairs;
    for (size_t c = 0; c < scene->collider_count; ++c) {
        if (scene->colliders[c].type == SB_COLLIDER_SPHERE && scene->colliders[c].inside) {
            std::snprintf(err, err_size, "engine box2d cannot express colliders[%zu]: particles inside a circle", c);
            return SB_ERR_UNSUPPORTED;
        }
    }
    for (size_t i = 0; contacts && i < scene->particle_count; ++i) {
        if (!scene->particles[i].fixed && !(scene->particles[i].radius > 0.0)) {
            std::snprintf(err, err_size, "engine box2d cannot collide particles[%zu]: radius 0 (a point has no shape)",
                          i);
            return SB_ERR_UNSUPPORTED;
        }
    }
    inst->world = std::make_unique<b2World>(b2Vec2((float)scene->gravity[0], (float)scene->gravity[1]));
    inst->world->SetAllowSleeping(false);
    inst->world->SetContinuousPhysics(inst->continuous);
    const size_t n = scene->particle_count;
    inst->x.assign(2 * n, 0.0);
    inst->v.assign(2 * n, 0.0);
    inst->f.assign(2 * n, 0.0);
    for (size_t i = 0; i < n; ++i) {
        const sb_particle &p = scene->particles[i];
        b2BodyDef def;
        def.type = p.fixed ? b2_staticBody : b2_dynamicBody;
        def.position.Set((float)p.x[0], (float)p.x[1]);
        def.fixedRotation = true;
        def.allowSleep = false;
        def.linearDamping = 0.0f;
        def.angularDamping = 0.0f;
        if (!p.fixed)
            def.linearVelocity.Set((float)p.v[0], (float)p.v[1]);
        b2Body *body = inst->world->CreateBody(&def);
        if (contacts && !p.fixed) {
            b2CircleShape circle;
            circle.m_radius = (float)p.radius;
            b2FixtureDef fixture;
            fixture.shape = &circle;
            fixture.density = 0.0f;  // the mass is set below
            fixture.restitution = (float)scene->contact.restitution;
            fixture.restitutionThreshold = 0.0f;
            fixture.friction = (float)scene->contact.friction;
            fixture.filter.categoryBits = kCategoryParticle;
            fixture.filter.maskBits = kCategoryStatic | (scene->contact.pairs ? kCategoryParticle : 0);
            body->CreateFixture(&fixture);
        }
        if (!p.fixed) {
            b2MassData mass;
            mass.mass = (float)p.mass;
            mass.center.SetZero();
            mass.I = 0.0f;  // rotation is fixed
            body->SetMassData(&mass);
        }
        inst->bodies.push_back(body);
    }
    if (scene->collider_count > 0) {
        b2BodyDef def;
        def.type = b2_staticBody;
        b2Body *ground = inst->world->CreateBody(&def);
        const float skin = b2_polygonRadius;
        for (size_t c = 0; c < scene->collider_count; ++c) {
            const sb_collider &col = scene->colliders[c];
            b2FixtureDef fixture;
            fixture.restitution = 0.0f;  // max(particle's, 0) = the scene's
            fixture.restitutionThreshold = 0.0f;
            fixture.friction = (float)scene->contact.friction;  // sqrt(mu mu) = mu
            fixture.filter.categoryBits = kCategoryStatic;
            fixture.filter.maskBits = kCategoryParticle;
            b2EdgeShape edge;
            b2PolygonShape box;
            b2CircleShape circle;
            if (col.type == SB_COLLIDER_PLANE) {
                const b2Vec2 n((float)col.normal[0], (float)col.normal[1]);
                const b2Vec2 t(-n.y, n.x);
                const b2Vec2 p0 = (float)(col.offset - skin) * n;
                edge.SetTwoSided(p0 - kPlaneHalfLength * t, p0 + kPlaneHalfLength * t);
                fixture.shape = &edge;
            } else if (col.type == SB_COLLIDER_BOX) {
                const float hx = (float)(0.5 * (col.max[0] - col.min[0])) - skin;
                const float hy = (float)(0.5 * (col.max[1] - col.min[1])) - skin;
                if (!(hx > 0.0f && hy > 0.0f)) {
                    std::snprintf(err, err_size, "engine box2d cannot express colliders[%zu]: thinner than twice its "
                                  "1 cm skin", c);
                    return SB_ERR_UNSUPPORTED;
                }
                box.SetAsBox(hx, hy, b2Vec2((float)(0.5 * (col.min[0] + col.max[0])), (float)(0.5 * (col.min[1] + col.max[1]))),
                             0.0f);
                fixture.shape = &box;
            } else {
                circle.m_radius = (float)col.radius;
                circle.m_p.Set((float)col.center[0], (float)col.center[1]);
                fixture.shape = &circle;
            }
            ground->CreateFixture(&fixture);
        }
    }
    if (joints) {
        for (size_t k = 0; k < scene->spring_count; ++k) {
            const sb_spring &sp = scene->springs[k];
            b2DistanceJointDef def;
            b2Body *a = inst->bodies[sp.a], *b = inst->bodies[sp.b];
            def.Initialize(a, b, a->GetPosition(), b->GetPosition());
            def.length = (float)sp.rest;
            def.minLength = 0.0f;
            def.maxLength = FLT_MAX;
            def.stiffness = (float)sp.k;
            def.damping = (float)sp.damping;
            def.collideConnected = false;
            inst->world->CreateJoint(&def);
        }
    }
    *out = inst.release();
    return SB_OK;
}

sb_status read_state(sb_instance *inst, double *positions, double *velocities)
{
    for (size_t i = 0; i < inst->bodies.size(); ++i) {
        const b2Vec2 p = inst->bodies[i]->GetPosition(), v = inst->bodies[i]->GetLinearVelocity();
        if (positions) {
            positions[2 * i] = p.x;
            positions[2 * i + 1] = p.y;
        }
        if (velocities) {
            velocities[2 * i] = v.x;
            velocities[2 * i + 1] = v.y;
        }
    }
    return SB_OK;
}

sb_status step(sb_instance *inst, double h, char *err, size_t err_size)
{
    if (inst->rigid)
        return box2d_bodies_step(inst->rigid, h, err, err_size);
    const sb_scene *s = inst->scene;
    if (s->drag > 0.0 || (!inst->use_joints && s->spring_count > 0)) {
        read_state(inst, inst->x.data(), inst->v.data());
        if (inst->use_joints) {
            for (size_t i = 0; i < inst->f.size(); ++i)
                inst->f[i] = s->particles[i / 2].fixed ? 0.0 : -s->drag * inst->v[i];
        } else {
            sb_adapter_scene_forces(s, inst->x.data(), inst->v.data(), inst->f.data());
        }
        for (size_t i = 0; i < inst->bodies.size(); ++i)
            if (!s->particles[i].fixed)
                inst->bodies[i]->ApplyForceToCenter(b2Vec2((float)inst->f[2 * i], (float)inst->f[2 * i + 1]), true);
    }
    inst->world->Step((float)h, inst->velocity_iterations, inst->position_iterations);
    // Box2D scales down any velocity that would move a body more than
    // b2_maxTranslation (2 m) in one step; count the steps where it had to.
    for (b2Body *b : inst->bodies) {
        const b2Vec2 v = b->GetLinearVelocity();
        if (b->GetType() == b2_dynamicBody && (v.x * v.x + v.y * v.y) * (float)(h * h) >= 0.999f * b2_maxTranslationSquared) {
            inst->capped_steps += 1;
            break;
        }
    }
    return SB_OK;
}

// ---- pair queries (ABI 1.1) ---------------------------------------------
// b2DynamicTree with one proxy per circle: each proxy's box queried against
// the tree gives the candidates; the exact test in double filters them.
// Boxes are built in float, so each is widened by a relative 1e-6 to stay
// conservative: no pair is lost to rounding.
const sb_method kPairMethods[] = {
    {"dynamic_tree", "b2DynamicTree (2-D): proxies created, then one Query per proxy", 0,
     SB_CAP_DIM2 | SB_CAP_PAIR_QUERY},
};

struct TreeQuery {
    const b2DynamicTree *tree;
    const double *c, *r;
    sb_pair_output *out;
    uint32_t self = 0;
    double candidates = 0;
    bool failed = false;
    bool QueryCallback(int32 proxy)
    {
        const uint32_t other = (uint32_t)(uintptr_t)tree->GetUserData(proxy);
        if (other <= self)  // each unordered pair once
            return true;
        candidates += 1;
        if (sb_adapter_spheres_overlap(c, r, 2, self, other) && sb_adapter_push_pair(out, self, other) != 0) {
            failed = true;
            return false;
        }
        return true;
    }
};

b2AABB box_of(const double *c, const double *r, size_t i)
{
    const double x = c[2 * i], y = c[2 * i + 1], pad = r[i] + 1e-6 * (std::fabs(x) + std::fabs(y) + r[i]) + 1e-30;
    b2AABB box;
    box.lowerBound.Set((float)(x - pad), (float)(y - pad));
    box.upperBound.Set((float)(x + pad), (float)(y + pad));
    return box;
}

sb_status pairs(const char *method, size_t n, int dim, const double *c, const double *r, sb_pair_output *out,
                char *err, size_t err_size)
{
    if (std::strcmp(method, "dynamic_tree") != 0) {
        std::snprintf(err, err_size, "engine box2d has no pair method \"%s\" (dynamic_tree)", method);
        return SB_ERR_INVALID;
    }
    if (dim != 2) {
        std::snprintf(err, err_size, "engine box2d is a 2-D engine; the sphere set is %d-D", dim);
        return SB_ERR_UNSUPPORTED;
    }
    const uint64_t t0 = sb_adapter_now_ns();
    b2DynamicTree tree;
    std::vector<int32> proxies(n);
    for (size_t i = 0; i < n; ++i)
        proxies[i] = tree.CreateProxy(box_of(c, r, i), (void *)(uintptr_t)i);
    const uint64_t t1 = sb_adapter_now_ns();
    TreeQuery q{&tree, c, r, out};
    for (size_t i = 0; i < n && !q.failed; ++i) {
        q.self = (uint32_t)i;
        tree.Query(&q, tree.GetFatAABB(proxies[i]));
    }
    const uint64_t t2 = sb_adapter_now_ns();
    return sb_adapter_pairs_done(out, n, q.failed, t0, t1, t2, q.candidates, err, err_size);
}

}  // namespace

extern "C" {

static sb_status box2d_pairs(const char *method, size_t n, int dim, const double *centers, const double *radii,
                             sb_pair_output *out, char *err, size_t err_size)
{
    try {
        return pairs(method, n, dim, centers, radii, out, err, err_size);
    } catch (...) {
        std::snprintf(err, err_size, "Box2D raised an exception in its dynamic tree");
        return SB_ERR_INTERNAL;
    }
}

static sb_status box2d_create(const sb_scene *scene, const char *method, const sb_option *options,
                              size_t option_count, sb_instance **out, char *err, size_t err_size)
{
    try {
        return create(scene, method, options, option_count, out, err, err_size);
    } catch (const std::bad_alloc &) {
        std::snprintf(err, err_size, "out of memory in Box2D");
        return SB_ERR_NOMEM;
    } catch (...) {
        std::snprintf(err, err_size, "Box2D raised an exception while building the world");
        return SB_ERR_INTERNAL;
    }
}

static sb_status box2d_step(sb_instance *inst, double h, char *err, size_t err_size)
{
    try {
        return step(inst, h, err, err_size);
    } catch (...) {
        std::snprintf(err, err_size, "Box2D raised an exception in Step");
        return SB_ERR_INTERNAL;
    }
}

static sb_status box2d_read_state(sb_instance *inst, double *positions, double *velocities)
{
    try {
        return read_state(inst, positions, velocities);
    } catch (...) {
        return SB_ERR_INTERNAL;
    }
}

static void box2d_destroy(sb_instance *inst)
{
    try {
        delete inst;
    } catch (...) {
    }
}

static sb_status box2d_read_bodies(sb_instance *inst, sb_body_state *out)
{
    try {
        return inst->rigid ? box2d_bodies_read(inst->rigid, out) : SB_OK;
    } catch (...) {
        return SB_ERR_INTERNAL;
    }
}

static size_t box2d_counters(sb_instance *inst, sb_counter *out, size_t capacity)
{
    if (capacity > 0) {
        out[0].name = "translation_capped_steps";
        out[0].value = inst->capped_steps;
    }
    return 1;
}

static char box2d_version[32];

static sb_engine box2d_engine = {
    SB_ABI_MAJOR, SB_ABI_MINOR, (uint32_t)sizeof(sb_engine), "box2d", box2d_version,
    SB_PRECISION_FLOAT, kCaps | SB_CAP_RIGID_BODIES | SB_CAP_HINGE_JOINTS, (uint32_t)(sizeof kMethods / sizeof kMethods[0]), kMethods,
    box2d_create, box2d_step, box2d_read_state, box2d_destroy, box2d_counters,
    (uint32_t)(sizeof kPairMethods / sizeof kPairMethods[0]), kPairMethods, box2d_pairs,
    0, nullptr, nullptr /* no mesh queries yet */, box2d_read_bodies};

SB_PLUGIN_EXPORT const sb_engine *sb_plugin_entry(uint32_t, uint32_t)
{
    std::snprintf(box2d_version, sizeof box2d_version, "%d.%d.%d", b2_version.major, b2_version.minor,
                  b2_version.revision);
    return &box2d_engine;
}

}  // extern "C"
