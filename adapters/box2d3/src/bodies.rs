//! Box2D v3 rigid bodies and revolute joints (method `revolute_joint`).
//!
//! Mapping (2-D scenes of bodies, joints and planes; particles, springs,
//! drag or sphere and box colliders beside them are refused):
//! - a body is a dynamic b2Body whose origin is its centre of mass
//!   (position x, rotation (cos a, sin a) with q = (cos a/2, 0, 0, sin a/2))
//!   with its mass data set directly: b2Body_SetMassData{m, center (0, 0),
//!   rotationalInertia}, the inertia about the centre of mass in Box2D v3,
//!   here the scene's moment about z (the inertia turned by inertia_frame:
//!   I_zz = sum_i I_i (R e_i . z)^2), after its shape is made (density 0),
//!   so no shape's density recomputes it;
//! - velocities: linear of the centre of mass, angular w = omega_z;
//! - a hinge (its axis must be +-z) is a b2RevoluteJoint whose two local
//!   frames are the world anchor in each body's frame, turned so the frames
//!   coincide at t = 0; b = world is a static body at the origin; no limit,
//!   spring or motor; collideConnected off;
//! - Box2D v3's joints are soft: each substep's position error is fed back
//!   through a spring of constraintHertz (60 Hz by default, b2JointDef; the
//!   solver uses min(hertz, substep rate / 4)) and constraintDampingRatio
//!   (2 by default), options joint_hertz and joint_damping_ratio; 4 substeps
//!   (Box2D's recommended count, option substeps). There is no b2WorldDef
//!   jointHertz/jointDampingRatio in 3.2: they moved to each joint's def;
//! - defaults made explicit: sleeping off (world and body), damping 0, the
//!   world's maximumLinearSpeed (400 m/s) lifted to 1e30, continuous
//!   collision off, and the angular-speed cap |w| <= B2_MAX_ROTATION / dt =
//!   (pi/4) / dt (785 rad/s at dt 1e-3, solver.c) lifted by each body's
//!   allowFastRotation.
//!
//! - contacts (issue 24): a body's shape is a shape at its centre, a circle,
//!   a box polygon (b2MakeBox: radius 0, so its surface is where the scene
//!   says) or a capsule along the body's y axis; a plane is a static 2 km
//!   segment along its line (Box2D has no half-space). Bodies meet the
//!   planes always and each other only with `contact.pairs` (filter bits).
//!   Every shape has the scene's mu and e; Box2D combines frictions by the
//!   geometric mean and restitutions by the max (frictionCallback and
//!   restitutionCallback left NULL: its defaults), equal on both sides, so
//!   the pair's are the scene's. Friction per manifold point, one tangent
//!   (2-D: a cone and a pyramid are one), |lambda_t| <= mu lambda_n, solved
//!   in the substeps and the relax iterations; rolling resistance and
//!   tangent speed 0. Restitution after the substeps for points that bore an
//!   impulse, threshold restitutionThreshold = 0 (default 1 m/s). Soft
//!   contacts: contact_hertz 30 between bodies and twice that (60 Hz)
//!   against a static body, each capped at an eighth of the substep rate
//!   (500 Hz at 1 ms and 4 substeps: physics_world.c), contact_damping_ratio
//!   10, the push-out capped at contact_speed = 3 m/s (b2WorldDef, Box2D's
//!   defaults set);
//!   speculative contacts from 4 linear slops (0.02 m, B2_SPECULATIVE_DISTANCE)
//!   with no slop dead zone in the solver; contact softening off; contact
//!   recycling on for every body (Box2D's default: a manifold's anchors are
//!   kept until the pair has moved 10 slops, 0.05 m; option
//!   `contact_recycling=0` recomputes them every step: a rolling disc then
//!   keeps its contact point under it, and the ten-box stack falls at
//!   30 Hz); continuous collision off; `threads=N` workers of Box2D's own
//!   scheduler (1, the default: the caller's thread alone).
//!
//! Each substep is Box2D's soft step: velocities from gravity, joint
//! impulses with the soft position feedback (warm-started), positions
//! x += h v, then a relax iteration without the feedback and restitution;
//! float state.
use boxdd_sys::ffi::*;
use stepbench_abi::*;

/// The options of `revolute_joint`: substeps, the joints' and the contacts' softness.
pub struct JointOptions {
    pub substeps: i32,
    pub hertz: f32,
    pub damping_ratio: f32,
    /// b2WorldDef.contactHertz (Box2D's default 30 Hz).
    pub contact_hertz: f32,
    /// b2WorldDef.contactDampingRatio (default 10).
    pub contact_damping_ratio: f32,
    /// b2WorldDef.contactSpeed: the push-out cap, m/s (default 3).
    pub contact_speed: f32,
    /// b2BodyDef.enableContactRecycling on every body (default true).
    pub contact_recycling: bool,
    /// b2WorldDef.workerCount: 1, the caller's thread; n > 1, Box2D's own
    /// scheduler with n workers (no task callbacks given: physics_world.c).
    pub threads: i32,
}

/// `revolute_joint`'s options, or SB_ERR_INVALID naming the bad one.
///
/// # Safety
/// As for [`stepbench_abi::options`].
pub unsafe fn joint_options(opts: *const sb_option, count: usize) -> Result<JointOptions, (sb_status, String)> {
    let mut o = JointOptions { substeps: 4, hertz: 60.0, damping_ratio: 2.0, contact_hertz: 30.0, contact_damping_ratio: 10.0, contact_speed: 3.0, contact_recycling: true, threads: 1 };
    let known = ["substeps", "joint_hertz", "joint_damping_ratio", "contact_hertz", "contact_damping_ratio", "contact_speed", "contact_recycling", "threads"];
    let bad = |e: String| (SB_ERR_INVALID, e);
    for (name, value) in known_options("box2d3", opts, count, &known)? {
        match name {
            "substeps" => o.substeps = substeps_value(value)? as i32,
            "joint_hertz" => o.hertz = option_number(name, value, 1e-3, 1e9).map_err(bad)? as f32,
            "joint_damping_ratio" => o.damping_ratio = option_number(name, value, 0.0, 1e9).map_err(bad)? as f32,
            "contact_hertz" => o.contact_hertz = option_number(name, value, 1e-3, 1e9).map_err(bad)? as f32,
            "contact_damping_ratio" => o.contact_damping_ratio = option_number(name, value, 0.0, 1e9).map_err(bad)? as f32,
            "contact_recycling" => o.contact_recycling = option_count(name, value, 0, 1).map_err(bad)? == 1,
            "threads" => o.threads = option_count(name, value, 1, 64).map_err(bad)? as i32,
            _ => o.contact_speed = option_number(name, value, 0.0, 1e30).map_err(bad)? as f32,
        }
    }
    Ok(o)
}

/// The body's moment about its body z axis: z . R diag(I) R^T z, with R
/// the principal frame's orientation in the body frame.
fn moment_about_z(b: &sb_body) -> f64 {
    let [w, x, y, z] = b.inertia_frame;
    let r = [2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)];
    (0..3).map(|i| b.inertia[i] * r[i] * r[i]).sum()
}

/// Refuses what a 2-D world of bodies and revolute joints cannot hold.
///
/// # Safety
/// As for [`stepbench_abi::bodies`].
pub unsafe fn check_scene(s: &sb_scene) -> Result<(), (sb_status, String)> {
    if s.dim != 2 {
        return Err((SB_ERR_UNSUPPORTED, format!("box2d3: a 2-D engine; the scene is {}-D", s.dim)));
    }
    if s.particle_count > 0 || s.spring_count > 0 || s.drag > 0.0 {
        return Err((
            SB_ERR_UNSUPPORTED,
            format!(
                "box2d3: method revolute_joint takes bodies, joints and planes only; the scene also has {} particles, {} springs{}",
                s.particle_count,
                s.spring_count,
                if s.drag > 0.0 { " and drag" } else { "" }
            ),
        ));
    }
    if let Some(k) = colliders(s).iter().position(|c| c.type_ != SB_COLLIDER_PLANE) {
        let kind = if colliders(s)[k].type_ == SB_COLLIDER_SPHERE { "sphere" } else { "box" };
        let why = format!("method revolute_joint cannot express colliders[{k}]: a {kind} collider (box2d3's rigid bodies meet planes only)");
        return Err((SB_ERR_UNSUPPORTED, why));
    }
    let n = bodies(s).len();
    for (i, b) in bodies(s).iter().enumerate() {
        if b.q[1].abs() > 1e-9 || b.q[2].abs() > 1e-9 || b.omega[0] != 0.0 || b.omega[1] != 0.0 || b.x[2] != 0.0 || b.v[2] != 0.0 {
            return Err((SB_ERR_UNSUPPORTED, format!("box2d3: cannot express bodies[{i}]: it leaves the plane (a 2-D body turns about z only)")));
        }
        if !matches!(b.shape.type_, SB_SHAPE_NONE | SB_SHAPE_SPHERE | SB_SHAPE_BOX | SB_SHAPE_CAPSULE) {
            return Err((SB_ERR_INVALID, format!("box2d3: bodies[{i}] has an unknown shape type {}", b.shape.type_)));
        }
        if !(b.mass > 0.0 && moment_about_z(b) > 0.0) {
            return Err((SB_ERR_INVALID, format!("box2d3: bodies[{i}]: mass and moment about z must be > 0")));
        }
    }
    for (k, j) in joints(s).iter().enumerate() {
        if j.type_ != SB_JOINT_HINGE {
            return Err((SB_ERR_UNSUPPORTED, format!("box2d3: cannot express joints[{k}]: only hinges (revolute joints)")));
        }
        if j.a as usize >= n || (j.b != SB_WORLD && j.b as usize >= n) || j.a == j.b {
            return Err((SB_ERR_INVALID, format!("box2d3: joints[{k}] joins bodies {} and {}; the scene has {n} bodies", j.a, j.b)));
        }
        if (j.axis[2].abs() - 1.0).abs() > 1e-9 {
            return Err((
                SB_ERR_UNSUPPORTED,
                format!("box2d3: cannot express joints[{k}]: a 2-D hinge turns about z; its axis is {:?}", j.axis),
            ));
        }
    }
    Ok(())
}

/// Half the length of the static segment a plane becomes, m.
const PLANE_HALF_LENGTH: f32 = 1000.0;
/// Filter categories: the bodies, and the planes' static bodies.
const BODY: u64 = 1;
const PLANE: u64 = 2;

/// A shape def with the scene's surface: mu and e (combined by Box2D's
/// geometric mean and max: the scene's), no rolling resistance or tangent speed.
fn surface(s: &sb_scene, category: u64, mask: u64) -> b2ShapeDef {
    let mut def = unsafe { b2DefaultShapeDef() };
    def.material.friction = s.contact.friction as f32;
    def.material.restitution = s.contact.restitution as f32;
    def.material.rollingResistance = 0.0;
    def.material.tangentSpeed = 0.0;
    def.density = 0.0; // the mass is set after, by b2Body_SetMassData
    def.filter.categoryBits = category;
    def.filter.maskBits = mask;
    def
}

/// The body's shape at its centre: a circle, a box (radius 0) or a capsule
/// along its y axis; nothing for SB_SHAPE_NONE.
///
/// # Safety
/// `id` is a body of a live world.
unsafe fn add_shape(id: b2BodyId, def: &b2ShapeDef, sh: &sb_shape) {
    let centre = b2Vec2 { x: 0.0, y: 0.0 };
    match sh.type_ {
        SB_SHAPE_SPHERE => {
            b2CreateCircleShape(id, def, &b2Circle { center: centre, radius: sh.radius as f32 });
        }
        SB_SHAPE_BOX => {
            b2CreatePolygonShape(id, def, &b2MakeBox(sh.half_extents[0] as f32, sh.half_extents[1] as f32));
        }
        SB_SHAPE_CAPSULE => {
            let h = sh.half_length as f32;
            let capsule = b2Capsule { center1: b2Vec2 { x: 0.0, y: -h }, center2: b2Vec2 { x: 0.0, y: h }, radius: sh.radius as f32 };
            b2CreateCapsuleShape(id, def, &capsule);
        }
        _ => {}
    }
}

/// Each plane as a static segment of 2 km along its line, through normal * offset.
///
/// # Safety
/// `world` is live.
unsafe fn add_planes(world: b2WorldId, s: &sb_scene) {
    let def = surface(s, PLANE, BODY);
    for c in colliders(s) {
        let mut body = b2DefaultBodyDef();
        body.type_ = b2BodyType_b2_staticBody;
        let id = b2CreateBody(world, &body);
        let (nx, ny) = (c.normal[0] as f32, c.normal[1] as f32);
        let at = b2Vec2 { x: nx * c.offset as f32, y: ny * c.offset as f32 };
        let along = b2Vec2 { x: -ny * PLANE_HALF_LENGTH, y: nx * PLANE_HALF_LENGTH };
        let segment = b2Segment {
            point1: b2Vec2 { x: at.x - along.x, y: at.y - along.y },
            point2: b2Vec2 { x: at.x + along.x, y: at.y + along.y },
        };
        b2CreateSegmentShape(id, &def, &segment);
    }
}

fn angle_of(q: &[f64; 4]) -> f64 {
    2.0 * q[3].atan2(q[0])
}

/// The world of the scene's bodies and joints, and the bodies in scene order.
///
/// # Safety
/// As for [`stepbench_abi::bodies`]; the scene has passed [`check_scene`].
pub unsafe fn build(s: &sb_scene, o: &JointOptions) -> (b2WorldId, Vec<b2BodyId>) {
    let mut def = b2DefaultWorldDef();
    def.gravity = b2Vec2 { x: s.gravity[0] as f32, y: s.gravity[1] as f32 };
    def.enableSleep = false;
    def.enableContinuous = false;
    def.maximumLinearSpeed = 1e30; // the default caps speeds at 400 m/s
    def.workerCount = o.threads; // > 1: Box2D's built-in scheduler
    def.restitutionThreshold = 0.0; // the default bounces only above 1 m/s
    def.contactHertz = o.contact_hertz;
    def.contactDampingRatio = o.contact_damping_ratio;
    def.contactSpeed = o.contact_speed;
    def.enableContactSoftening = false;
    def.frictionCallback = None; // Box2D's geometric mean
    def.restitutionCallback = None; // Box2D's max
    let world = b2CreateWorld(&def);
    let contacts = s.collider_count > 0 || s.contact.pairs != 0;
    let body_shape = surface(s, BODY, if s.contact.pairs != 0 { BODY | PLANE } else { PLANE });
    let mut ids = Vec::with_capacity(s.body_count);
    for b in bodies(s) {
        let a = angle_of(&b.q);
        let mut body = b2DefaultBodyDef();
        body.type_ = b2BodyType_b2_dynamicBody;
        body.position = b2Vec2 { x: b.x[0] as f32, y: b.x[1] as f32 };
        body.rotation = b2Rot { c: a.cos() as f32, s: a.sin() as f32 };
        body.linearVelocity = b2Vec2 { x: b.v[0] as f32, y: b.v[1] as f32 };
        body.angularVelocity = b.omega[2] as f32;
        body.linearDamping = 0.0;
        body.angularDamping = 0.0;
        body.enableSleep = false;
        body.allowFastRotation = true; // else |w| is capped at (pi/4) / dt
        body.enableContactRecycling = o.contact_recycling; // Box2D's default true: anchors kept until 0.05 m of motion
        body.isBullet = false;
        let id = b2CreateBody(world, &body);
        if contacts {
            add_shape(id, &body_shape, &b.shape);
        }
        // about the centre of mass (Box2D v3), the origin here
        b2Body_SetMassData(id, b2MassData { mass: b.mass as f32, center: b2Vec2 { x: 0.0, y: 0.0 }, rotationalInertia: moment_about_z(b) as f32 });
        ids.push(id);
    }
    if s.collider_count > 0 {
        add_planes(world, s);
    }
    let mut ground = None;
    let scene_bodies = bodies(s);
    for j in joints(s) {
        // the anchor in a body's frame, and the frame turned back by the body's angle so both coincide at t = 0
        let frame = |i: u32| -> b2Transform {
            let (x, a) = if i == SB_WORLD { ([0.0; 3], 0.0) } else { (scene_bodies[i as usize].x, angle_of(&scene_bodies[i as usize].q)) };
            let (dx, dy) = (j.anchor[0] - x[0], j.anchor[1] - x[1]);
            let (c, sn) = (a.cos(), a.sin());
            b2Transform {
                p: b2Vec2 { x: (c * dx + sn * dy) as f32, y: (-sn * dx + c * dy) as f32 },
                q: b2Rot { c: c as f32, s: -sn as f32 },
            }
        };
        let parent = if j.b == SB_WORLD {
            *ground.get_or_insert_with(|| {
                let mut body = b2DefaultBodyDef();
                body.type_ = b2BodyType_b2_staticBody;
                b2CreateBody(world, &body)
            })
        } else {
            ids[j.b as usize]
        };
        let mut def = b2DefaultRevoluteJointDef();
        def.base.bodyIdA = parent;
        def.base.bodyIdB = ids[j.a as usize];
        def.base.localFrameA = frame(j.b);
        def.base.localFrameB = frame(j.a);
        def.base.constraintHertz = o.hertz;
        def.base.constraintDampingRatio = o.damping_ratio;
        def.base.collideConnected = false;
        def.enableLimit = false;
        def.enableSpring = false;
        def.enableMotor = false;
        b2CreateRevoluteJoint(world, &def);
    }
    (world, ids)
}

/// The bodies' states in the scene's frames.
///
/// # Safety
/// `ids` are bodies of a live world.
pub unsafe fn read(ids: &[b2BodyId], out: &mut [sb_body_state]) {
    for (id, st) in ids.iter().zip(out.iter_mut()) {
        let (p, v, r) = (b2Body_GetPosition(*id), b2Body_GetLinearVelocity(*id), b2Body_GetRotation(*id));
        let half = 0.5 * (r.s as f64).atan2(r.c as f64);
        st.x = [p.x as f64, p.y as f64, 0.0];
        st.q = [half.cos(), 0.0, 0.0, half.sin()];
        st.v = [v.x as f64, v.y as f64, 0.0];
        st.omega = [0.0, 0.0, b2Body_GetAngularVelocity(*id) as f64];
    }
}
