//! Box2D v3 rigid bodies and revolute joints (method `revolute_joint`).
//!
//! Mapping (2-D scenes of bodies and joints only; particles, springs or
//! colliders beside them are refused):
//! - a body is a dynamic b2Body whose origin is its centre of mass
//!   (position x, rotation (cos a, sin a) with q = (cos a/2, 0, 0, sin a/2))
//!   with its mass data set directly: b2Body_SetMassData{m, center (0, 0),
//!   rotationalInertia}, the inertia about the centre of mass in Box2D v3,
//!   here the scene's moment about z (the inertia turned by inertia_frame:
//!   I_zz = sum_i I_i (R e_i . z)^2). No shape is made (no contacts yet), so
//!   no shape's density (updateBodyMass) recomputes the mass;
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
//! Each substep is Box2D's soft step: velocities from gravity, joint
//! impulses with the soft position feedback (warm-started), positions
//! x += h v, then a relax iteration without the feedback and restitution;
//! float state.
use boxdd_sys::ffi::*;
use stepbench_abi::*;

/// The options of `revolute_joint`: substeps and the joints' softness.
pub struct JointOptions {
    pub substeps: i32,
    pub hertz: f32,
    pub damping_ratio: f32,
}

/// `revolute_joint`'s options, or SB_ERR_INVALID naming the bad one.
///
/// # Safety
/// As for [`stepbench_abi::options`].
pub unsafe fn joint_options(opts: *const sb_option, count: usize) -> Result<JointOptions, (sb_status, String)> {
    let mut o = JointOptions { substeps: 4, hertz: 60.0, damping_ratio: 2.0 };
    for (name, value) in known_options("box2d3", opts, count, &["substeps", "joint_hertz", "joint_damping_ratio"])? {
        match name {
            "substeps" => o.substeps = substeps_value(value)? as i32,
            "joint_hertz" => o.hertz = option_number(name, value, 1e-3, 1e9).map_err(|e| (SB_ERR_INVALID, e))? as f32,
            _ => o.damping_ratio = option_number(name, value, 0.0, 1e9).map_err(|e| (SB_ERR_INVALID, e))? as f32,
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
    if s.particle_count > 0 || s.spring_count > 0 || s.collider_count > 0 || s.contact.pairs != 0 || s.drag > 0.0 {
        return Err((
            SB_ERR_UNSUPPORTED,
            format!(
                "box2d3: method revolute_joint takes bodies and joints only; the scene also has {} particles, {} springs, {} colliders{}",
                s.particle_count,
                s.spring_count,
                s.collider_count,
                if s.drag > 0.0 { " and drag" } else { "" }
            ),
        ));
    }
    let n = bodies(s).len();
    for (i, b) in bodies(s).iter().enumerate() {
        if b.q[1].abs() > 1e-9 || b.q[2].abs() > 1e-9 || b.omega[0] != 0.0 || b.omega[1] != 0.0 || b.x[2] != 0.0 || b.v[2] != 0.0 {
            return Err((SB_ERR_UNSUPPORTED, format!("box2d3: cannot express bodies[{i}]: it leaves the plane (a 2-D body turns about z only)")));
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
    def.workerCount = 1;
    let world = b2CreateWorld(&def);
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
        let id = b2CreateBody(world, &body);
        // about the centre of mass (Box2D v3), the origin here
        b2Body_SetMassData(id, b2MassData { mass: b.mass as f32, center: b2Vec2 { x: 0.0, y: 0.0 }, rotationalInertia: moment_about_z(b) as f32 });
        ids.push(id);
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
