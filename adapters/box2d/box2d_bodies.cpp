// Box2D 2.4.1 rigid bodies, revolute joints and contacts (method
// revolute_joint).
//
// Mapping (2-D scenes of bodies, joints and plane colliders; particles,
// springs, drag or sphere / box colliders beside them are refused):
//   - a body is a dynamic b2Body whose origin is the body's centre of mass
//     (position x, angle a with q = (cos a/2, 0, 0, sin a/2)) and whose
//     mass data is set directly, after its fixtures (density 0, so they add
//     no mass): b2MassData{m, center (0, 0), I}. b2MassData.I is about the
//     body ORIGIN and SetMassData subtracts m |center|^2 from it; with the
//     origin at the centre of mass that is the moment about the centre, the
//     scene's moment about z (inertia turned by inertia_frame:
//     I_zz = sum_i I_i (R e_i . z)^2);
//   - velocities: linear of the centre of mass, angular w = omega_z;
//   - a hinge (its axis must be +-z: a 2-D hinge) is a b2RevoluteJoint
//     initialised at the world anchor (each body keeps the anchor fixed in
//     its frame); b = world is a static ground body at the origin;
//     no limit, no motor, collideConnected off;
//   - contacts (only when the scene has colliders or sphere contacts): a
//     sphere is a b2CircleShape of its radius; a box a b2PolygonShape
//     (SetAsBox) shrunk by b2_polygonRadius = 2 b2_linearSlop = 1 cm, the
//     skin Box2D rounds every polygon and edge by (they collide at the skin's
//     outside), so the surface is the scene's; a capsule (along body y) the
//     same shrunk box of half sizes (r, h) and two circles of radius r at
//     y = +-h: the exact stadium (needs r > 1 cm). A plane is a two-sided
//     b2EdgeShape 2 kPlaneHalfLength = 2000 m long on a static body, along
//     the line n.x = offset moved by its skin to the inside. Bodies collide
//     with the planes, and with each other only when the scene asks for
//     sphere contacts (filter categories). Every fixture carries the scene's
//     friction mu and restitution e (Box2D combines sqrt(mu1 mu2) and
//     max(e1, e2): both return mu and e) and restitutionThreshold 0 (the
//     default 1 m/s would take the bounce out of any impact slower than
//     that: the cradle's 1 m/s is not "< -1 m/s"); Box2D takes the smaller
//     of two thresholds. Friction is Coulomb per manifold point (at most
//     two per pair, solved with the normals' 2x2 block solver), clamped by
//     mu times that point's normal impulse: in 2-D one tangent, so no cone
//     or pyramid question. Penetration is corrected in the position
//     iterations (not the velocities): C = clamp(b2_baumgarte 0.2
//     (separation + b2_linearSlop 5 mm), -b2_maxLinearCorrection 0.2 m, 0),
//     so an overlap of up to 5 mm is tolerated (hard-coded in b2_common.h,
//     not lifted; a body started on its surface stays within microns of it:
//     the velocity solver stops the approach). Continuous collision (time of impact) is
//     off for bodies (SetContinuousPhysics(false); no scene here tunnels);
//   - defaults made explicit: sleeping off (b2World::SetAllowSleeping and
//     every body's allowSleep), linear and angular damping 0, warm starting
//     on (Box2D's default); one world.Step(h, velocity_iterations,
//     position_iterations) per step, options with Box2D's usual 8 and 3;
//   - caps Box2D hard-codes (b2_common.h) and the adapter cannot lift: a
//     body turns at most b2_maxRotation = pi/2 rad and moves at most
//     b2_maxTranslation = 2 m in one step (the velocity is scaled down).
// Box2D integrates symplectic Euler (v += h (g + F/m), then x += h v) and
// then corrects the joints' and contacts' positions by Gauss-Seidel position
// iterations (nonlinear, b2_linearSlop = 5 mm tolerated, at most
// b2_maxLinearCorrection = 0.2 m a step); state in float.
#include "box2d_bodies.h"

#include <box2d/box2d.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <vector>

extern "C" {
#include "adapter_common.h"
}

struct Box2dBodies {
    const sb_scene *scene = nullptr;
    std::unique_ptr<b2World> world;
    std::vector<b2Body *> bodies;  // owned by the world, scene order
    int velocity_iterations = 8, position_iterations = 3;
};

size_t box2d_scene_body_count(const sb_scene *scene)
{
    if (scene->struct_size < offsetof(sb_scene, joints) + sizeof scene->joints)
        return 0;
    return scene->body_count;
}

namespace {

// The body's moment about its body z axis: z . R diag(I) R^T z, with R
// the principal frame's orientation in the body frame.
double moment_about_z(const sb_body &b)
{
    const double w = b.inertia_frame[0], x = b.inertia_frame[1], y = b.inertia_frame[2], z = b.inertia_frame[3];
    // the z components of R's columns, R e_i . z (third row of R)
    const double r20 = 2 * (x * z - w * y), r21 = 2 * (y * z + w * x), r22 = 1 - 2 * (x * x + y * y);
    return b.inertia[0] * r20 * r20 + b.inertia[1] * r21 * r21 + b.inertia[2] * r22 * r22;
}

constexpr uint16 kCategoryBody = 1, kCategoryStatic = 2;
// Box2D's skin on every polygon and edge, b2_polygonRadius = 2 b2_linearSlop = 1 cm.
constexpr float kSkin = b2_polygonRadius;
// Half the length of the edge standing for a plane: long enough for every
// scene here (the longest run, the rolling disc, covers 7 m), and its ends
// at 1e3 m keep float's 6e-5 m resolution.
constexpr float kPlaneHalfLength = 1000.0f;

// A fixture def with the scene's surface: Box2D combines two fixtures'
// friction as sqrt(mu1 mu2) and restitution as max(e1, e2), the threshold
// as the smaller; every fixture gets mu, e and threshold 0.
b2FixtureDef surface(const sb_contact_params &c)
{
    b2FixtureDef f;
    f.friction = (float)c.friction;
    f.restitution = (float)c.restitution;
    f.restitutionThreshold = 0.0f;  // default 1 m/s: no bounce below it
    f.density = 0.0f;  // the mass data is set directly
    return f;
}

// The body's shape as fixtures (none for SB_SHAPE_NONE): a circle; a box
// shrunk by the skin; a capsule along y as that box of half sizes (r, h)
// and two circles at y = +-h (the stadium exactly).
void add_shape(b2Body *body, const sb_shape &shape, const sb_contact_params &c, bool pairs)
{
    b2FixtureDef f = surface(c);
    f.filter.categoryBits = kCategoryBody;
    f.filter.maskBits = kCategoryStatic | (pairs ? kCategoryBody : 0);
    b2CircleShape circle;
    b2PolygonShape box;
    switch (shape.type) {
    case SB_SHAPE_NONE: return;
    case SB_SHAPE_SPHERE:
        circle.m_radius = (float)shape.radius;
        f.shape = &circle;
        body->CreateFixture(&f);
        return;
    case SB_SHAPE_BOX:
        box.SetAsBox((float)shape.half_extents[0] - kSkin, (float)shape.half_extents[1] - kSkin);
        f.shape = &box;
        body->CreateFixture(&f);
        return;
    case SB_SHAPE_CAPSULE:
        box.SetAsBox((float)shape.radius - kSkin, (float)shape.half_length);
        f.shape = &box;
        body->CreateFixture(&f);
        circle.m_radius = (float)shape.radius;
        f.shape = &circle;
        for (float end : {-1.0f, 1.0f}) {
            circle.m_p.Set(0.0f, end * (float)shape.half_length);
            body->CreateFixture(&f);
        }
        return;
    }
}

}  // namespace

sb_status box2d_bodies_create(const sb_scene *s, const sb_option *options, size_t option_count, Box2dBodies **out,
                              char *err, size_t err_size)
{
    *out = nullptr;
    auto w = std::make_unique<Box2dBodies>();
    w->scene = s;
    for (size_t i = 0; i < option_count; ++i) {
        const sb_option &o = options[i];
        if (std::strcmp(o.name, "velocity_iterations") == 0) {
            if (sb_adapter_option_count(&o, &w->velocity_iterations, err, err_size) != 0)
                return SB_ERR_INVALID;
        } else if (std::strcmp(o.name, "position_iterations") == 0) {
            if (sb_adapter_option_count(&o, &w->position_iterations, err, err_size) != 0)
                return SB_ERR_INVALID;
        } else {
            std::snprintf(err, err_size,
                          "method revolute_joint has no option \"%s\" (options: velocity_iterations, "
                          "position_iterations)",
                          o.name);
            return SB_ERR_INVALID;
        }
    }
    if (s->dim != 2) {
        std::snprintf(err, err_size, "engine box2d is a 2-D engine; the scene is %d-D", s->dim);
        return SB_ERR_UNSUPPORTED;
    }
    if (s->particle_count > 0 || s->spring_count > 0 || s->drag > 0) {
        std::snprintf(err, err_size,
                      "method revolute_joint takes bodies, joints and planes only; the scene also has %zu particles, "
                      "%zu springs%s",
                      s->particle_count, s->spring_count, s->drag > 0 ? " and drag" : "");
        return SB_ERR_UNSUPPORTED;
    }
    for (size_t c = 0; c < s->collider_count; ++c) {
        if (s->colliders[c].type != SB_COLLIDER_PLANE) {
            std::snprintf(err, err_size, "method revolute_joint cannot express colliders[%zu]: a %s collider (bodies "
                          "collide with planes only)", c, s->colliders[c].type == SB_COLLIDER_SPHERE ? "sphere" : "box");
            return SB_ERR_UNSUPPORTED;
        }
    }
    const bool contacts = s->collider_count > 0 || s->contact.pairs;
    const size_t n = box2d_scene_body_count(s);
    for (size_t i = 0; i < n; ++i) {
        const sb_body &b = s->bodies[i];
        if (std::fabs(b.q[1]) > 1e-9 || std::fabs(b.q[2]) > 1e-9 || b.omega[0] != 0 || b.omega[1] != 0 ||
            b.x[2] != 0 || b.v[2] != 0) {
            std::snprintf(err, err_size, "engine box2d cannot express bodies[%zu]: it leaves the plane (a 2-D body "
                          "turns about z only)", i);
            return SB_ERR_UNSUPPORTED;
        }
        if (!(b.mass > 0) || !(moment_about_z(b) > 0)) {
            std::snprintf(err, err_size, "bodies[%zu]: mass and moment about z must be > 0", i);
            return SB_ERR_INVALID;
        }
        const double thinnest = b.shape.type == SB_SHAPE_BOX ? std::fmin(b.shape.half_extents[0], b.shape.half_extents[1])
                                : b.shape.type == SB_SHAPE_CAPSULE ? b.shape.radius : INFINITY;
        if (contacts && !((float)thinnest > kSkin)) {  // in float, as the shape is built
            std::snprintf(err, err_size, "method revolute_joint cannot express body %zu: a %s %g m thick (Box2D rounds "
                          "polygons by b2_polygonRadius = %g m, so it must be thicker than %g m)", i,
                          b.shape.type == SB_SHAPE_BOX ? "box" : "capsule", 2 * thinnest, (double)kSkin,
                          2 * (double)kSkin);
            return SB_ERR_UNSUPPORTED;
        }
    }
    for (size_t k = 0; k < s->joint_count; ++k) {
        const sb_joint &j = s->joints[k];
        if (j.type != SB_JOINT_HINGE) {
            std::snprintf(err, err_size, "engine box2d cannot express joints[%zu]: only hinges (revolute joints)", k);
            return SB_ERR_UNSUPPORTED;
        }
        if (j.a >= n || (j.b != SB_WORLD && j.b >= n) || j.a == j.b) {
            std::snprintf(err, err_size, "joints[%zu] joins bodies %u and %u; the scene has %zu bodies", k, j.a, j.b, n);
            return SB_ERR_INVALID;
        }
        if (std::fabs(std::fabs(j.axis[2]) - 1.0) > 1e-9) {
            std::snprintf(err, err_size, "engine box2d cannot express joints[%zu]: a 2-D hinge turns about z; its "
                          "axis is (%g, %g, %g)", k, j.axis[0], j.axis[1], j.axis[2]);
            return SB_ERR_UNSUPPORTED;
        }
    }
    w->world = std::make_unique<b2World>(b2Vec2((float)s->gravity[0], (float)s->gravity[1]));
    w->world->SetAllowSleeping(false);
    w->world->SetWarmStarting(true);
    w->world->SetContinuousPhysics(false);
    for (size_t i = 0; i < n; ++i) {
        const sb_body &b = s->bodies[i];
        b2BodyDef def;
        def.type = b2_dynamicBody;
        def.position.Set((float)b.x[0], (float)b.x[1]);
        def.angle = (float)(2.0 * std::atan2(b.q[3], b.q[0]));
        def.linearVelocity.Set((float)b.v[0], (float)b.v[1]);
        def.angularVelocity = (float)b.omega[2];
        def.allowSleep = false;
        def.linearDamping = 0.0f;
        def.angularDamping = 0.0f;
        def.bullet = false;
        b2Body *body = w->world->CreateBody(&def);
        if (contacts)
            add_shape(body, b.shape, s->contact, s->contact.pairs);
        b2MassData mass;
        mass.mass = (float)b.mass;
        mass.center.SetZero();  // the origin is the centre of mass, so I below is about the centre
        mass.I = (float)moment_about_z(b);
        body->SetMassData(&mass);
        w->bodies.push_back(body);
    }
    b2Body *ground = nullptr;
    for (size_t c = 0; c < s->collider_count; ++c) {
        if (!ground) {
            b2BodyDef def;
            def.type = b2_staticBody;
            ground = w->world->CreateBody(&def);
        }
        // the line n.x = offset - skin, through its closest point to the origin
        const sb_collider &col = s->colliders[c];
        const b2Vec2 normal((float)col.normal[0], (float)col.normal[1]), along(-normal.y, normal.x);
        const b2Vec2 base = (float)(col.offset - kSkin) * normal;
        b2EdgeShape edge;
        edge.SetTwoSided(base - kPlaneHalfLength * along, base + kPlaneHalfLength * along);
        b2FixtureDef fixture = surface(s->contact);
        fixture.shape = &edge;
        fixture.filter.categoryBits = kCategoryStatic;
        fixture.filter.maskBits = kCategoryBody;
        ground->CreateFixture(&fixture);
    }
    for (size_t k = 0; k < s->joint_count; ++k) {
        const sb_joint &j = s->joints[k];
        if (j.b == SB_WORLD && !ground) {
            b2BodyDef def;
            def.type = b2_staticBody;
            ground = w->world->CreateBody(&def);
        }
        b2RevoluteJointDef def;
        def.Initialize(j.b == SB_WORLD ? ground : w->bodies[j.b], w->bodies[j.a],
                       b2Vec2((float)j.anchor[0], (float)j.anchor[1]));
        def.collideConnected = false;
        def.enableLimit = false;
        def.enableMotor = false;
        w->world->CreateJoint(&def);
    }
    *out = w.release();
    return SB_OK;
}

sb_status box2d_bodies_step(Box2dBodies *w, double h, char *err, size_t err_size)
{
    w->world->Step((float)h, w->velocity_iterations, w->position_iterations);
    for (size_t i = 0; i < w->bodies.size(); ++i) {
        const b2Vec2 p = w->bodies[i]->GetPosition(), v = w->bodies[i]->GetLinearVelocity();
        if (!std::isfinite(p.x + p.y + v.x + v.y + w->bodies[i]->GetAngle() + w->bodies[i]->GetAngularVelocity())) {
            std::snprintf(err, err_size, "box2d: bodies[%zu]'s state is not finite after a step of %g s", i, h);
            return SB_ERR_NUMERIC;
        }
    }
    return SB_OK;
}

sb_status box2d_bodies_read(const Box2dBodies *w, sb_body_state *out)
{
    for (size_t i = 0; i < w->bodies.size(); ++i) {
        const b2Body *b = w->bodies[i];
        const b2Vec2 p = b->GetWorldCenter(), v = b->GetLinearVelocity();
        const double half = 0.5 * (double)b->GetAngle();
        sb_body_state &st = out[i];
        st.x[0] = p.x, st.x[1] = p.y, st.x[2] = 0.0;
        st.q[0] = std::cos(half), st.q[1] = 0.0, st.q[2] = 0.0, st.q[3] = std::sin(half);
        st.v[0] = v.x, st.v[1] = v.y, st.v[2] = 0.0;
        st.omega[0] = 0.0, st.omega[1] = 0.0, st.omega[2] = b->GetAngularVelocity();
    }
    return SB_OK;
}

void box2d_bodies_destroy(Box2dBodies *w)
{
    delete w;
}
