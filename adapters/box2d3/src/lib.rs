//! Box2D v3 as a stepbench plugin: Box2D 3.2, the rewrite of the Box2D 2.4
//! adapters/box2d runs (a soft-step solver with substeps), built by the
//! boxdd-sys crate (0.6.0, pinned) from its bundled C source in single
//! precision, behind the C ABI through adapters/rust_abi. 2-D only.
//!
//! A particle is a dynamic body without shapes whose mass is set directly
//! (b2Body_SetMassData), rotation locked, never asleep, no damping; a pinned
//! particle a static body. The world's speed cap is lifted and continuous
//! collision is off. One b2World_Step(h, substeps) per step, substeps 1
//! unless `substeps=N`: with one substep Box2D's soft step is v += h (g +
//! F/m), x += h v, symplectic Euler in float.
//!
//! Springs: `forces` applies them (the core's formula) with drag as forces
//! each step; `distance_joint` maps each to a b2DistanceJoint spring, which
//! Box2D gives as a frequency and a damping ratio, not N/m and N s/m. For a
//! spring between masses m1 and m2 the pair's effective mass is
//! m_eff = m1 m2 / (m1 + m2) (m against a pinned end), and
//!   hertz = sqrt(k / m_eff) / (2 pi),  dampingRatio = c / (2 sqrt(k m_eff)),
//! so m_eff (2 pi hertz)^2 = k and 2 m_eff zeta omega = c: the same spring.
//!
//! Rigid bodies: `revolute_joint` maps the scene's bodies and hinges
//! (bodies.rs has the mapping), with their contacts against planes and
//! each other (issue 24); on a scene of particles alone it is the `forces`
//! mapping (no springs or pins), with its 4 substeps.
use std::ffi::{c_char, c_int};
use std::sync::atomic::{AtomicPtr, Ordering};
use std::sync::OnceLock;

use boxdd_sys::ffi::*;
use stepbench_abi::*;

mod bodies;
mod pairs;

const CAPS: u64 = SB_CAP_DIM2 | SB_CAPS_RIGID_BODY_ENGINE;

/// Half the length of the static segment a plane becomes, m.
const PLANE_HALF_LENGTH: f32 = 1000.0;

/// Shapes for the scene's contacts. Particles get circles of their radius
/// (density 0: their mass is set after, by b2Body_SetMassData), colliders static shapes: a plane a
/// 2 km segment along its line, a sphere a circle, a box a polygon (no
/// rounding, so its surface is where the scene says). Every shape carries
/// the scene's restitution and friction: Box2D takes the larger
/// restitution and the geometric mean of frictions, equal on both sides,
/// so the pair's are the scene's; the world's restitution threshold is 0.
/// Particles meet each other only with `contact.pairs` (filter bits).
///
/// # Safety
/// As for [`stepbench_abi::particles`]; `bodies` are the particles' bodies.
unsafe fn add_contacts(world: b2WorldId, bodies: &[b2BodyId], s: &sb_scene) {
    const PARTICLE: u64 = 1;
    const STATIC: u64 = 2;
    let mut def = b2DefaultShapeDef();
    def.material.restitution = s.contact.restitution as f32;
    def.material.friction = s.contact.friction as f32;
    def.density = 0.0; // and updateBodyMass left on: a body whose mass is not updated is "dirty" to Box2D's checks
    def.filter.categoryBits = PARTICLE;
    def.filter.maskBits = if s.contact.pairs != 0 { PARTICLE | STATIC } else { STATIC };
    for (i, p) in particles(s).iter().enumerate() {
        let circle = b2Circle { center: b2Vec2 { x: 0.0, y: 0.0 }, radius: p.radius as f32 };
        b2CreateCircleShape(bodies[i], &def, &circle);
    }
    def.filter.categoryBits = STATIC;
    def.filter.maskBits = PARTICLE;
    for c in colliders(s) {
        let mut body = b2DefaultBodyDef();
        body.type_ = b2BodyType_b2_staticBody;
        let id = b2CreateBody(world, &body);
        match c.type_ {
            SB_COLLIDER_PLANE => {
                let (nx, ny) = (c.normal[0] as f32, c.normal[1] as f32);
                let at = b2Vec2 { x: nx * c.offset as f32, y: ny * c.offset as f32 };
                let along = b2Vec2 { x: -ny * PLANE_HALF_LENGTH, y: nx * PLANE_HALF_LENGTH };
                let segment = b2Segment {
                    point1: b2Vec2 { x: at.x - along.x, y: at.y - along.y },
                    point2: b2Vec2 { x: at.x + along.x, y: at.y + along.y },
                };
                b2CreateSegmentShape(id, &def, &segment);
            }
            SB_COLLIDER_SPHERE => {
                let circle = b2Circle { center: vec2(&c.center), radius: c.radius as f32 };
                b2CreateCircleShape(id, &def, &circle);
            }
            _ => {
                let half = [0.5 * (c.max[0] - c.min[0]), 0.5 * (c.max[1] - c.min[1])];
                let centre = [0.5 * (c.max[0] + c.min[0]), 0.5 * (c.max[1] + c.min[1])];
                let polygon = b2MakeOffsetBox(half[0] as f32, half[1] as f32, vec2(&centre), b2Rot { c: 1.0, s: 0.0 });
                b2CreatePolygonShape(id, &def, &polygon);
            }
        }
    }
}

/// What `revolute_joint` claims: planar bodies and hinges, and their
/// contacts with planes and each other, with friction and restitution.
const RIGID_CAPS: u64 = SB_CAP_DIM2
    | SB_CAP_RIGID_BODIES
    | SB_CAP_HINGE_JOINTS
    | SB_CAP_PLANE
    | SB_CAP_SPHERE_CONTACTS
    | SB_CAP_FRICTION
    | SB_CAP_RESTITUTION;

static METHODS: StaticMethods<3> = StaticMethods([
    sb_method {
        name: c"forces".as_ptr(),
        description: c"springs and drag as forces the adapter applies each step; Box2D v3 integrates (symplectic Euler, float, 1 substep; substeps=N)".as_ptr(),
        order: 1,
        capabilities: CAPS,
    },
    sb_method {
        name: c"distance_joint".as_ptr(),
        description: c"springs as b2DistanceJoint springs (hertz and damping ratio from k, c and the pair's effective mass), drag as a force".as_ptr(),
        order: 1,
        capabilities: CAPS,
    },
    sb_method {
        name: c"revolute_joint".as_ptr(),
        description: c"bodies as b2Body (mass data at the centre), hinges as soft b2RevoluteJoint (joint_hertz=60, joint_damping_ratio=2, substeps=4); float, sleep off, damping 0, speed caps lifted; contacts: circle, box (radius 0), capsule shapes, planes as static 2 km segments, friction one tangent a point (geometric-mean combine), restitution max combine with restitutionThreshold 0 (default 1 m/s), soft contacts contact_hertz=30 (60 against static bodies), contact_damping_ratio=10, contact_speed=3 m/s, speculative distance 0.02 m, no slop dead zone, contact softening off, contact_recycling=1 (Box2D's default: anchors kept until 0.05 m of motion), continuous off, threads=1 (N: Box2D's scheduler with N workers)".as_ptr(),
        order: 1,
        capabilities: RIGID_CAPS,
    },
]);

/// The spring of one scene spring as Box2D states it: (hertz, damping ratio).
pub fn joint_spring(k: f64, c: f64, m1: Option<f64>, m2: Option<f64>) -> (f64, f64) {
    let m_eff = match (m1, m2) {
        (Some(a), Some(b)) => a * b / (a + b),
        (Some(a), None) | (None, Some(a)) => a,
        (None, None) => 1.0, // both pinned: the joint never acts
    };
    let omega = (k / m_eff).sqrt();
    (omega / (2.0 * std::f64::consts::PI), c / (2.0 * (k * m_eff).sqrt()))
}

struct World {
    world: b2WorldId,
    bodies: Vec<b2BodyId>,
    scene: *const sb_scene,
    native_springs: bool,
    substeps: i32,
    x: Vec<f64>,
    v: Vec<f64>,
    f: Vec<f64>,
    /// `bodies` are the scene's rigid bodies (method revolute_joint), not particles
    rigid: bool,
}

/// The first of Box2D's own checks (B2_ASSERT) that failed since the step
/// began: its condition's text, static in Box2D. Its default handler traps
/// (SIGILL); ours notes the check and lets Box2D go on, and the step then
/// ends the run as a numeric failure.
static FAILED_CHECK: AtomicPtr<c_char> = AtomicPtr::new(std::ptr::null_mut());

unsafe extern "C" fn note_failed_check(condition: *const c_char, _file: *const c_char, _line: c_int) -> c_int {
    let _ = FAILED_CHECK.compare_exchange(std::ptr::null_mut(), condition as *mut c_char, Ordering::SeqCst, Ordering::SeqCst);
    0 // do not break
}

/// Largest position, or velocity times h, the float state may reach before
/// the run is ended (float's largest is 3.4e38; Box2D's own checks abort).
const FLOAT_STATE_LIMIT: f64 = 1e30;

fn vec2(a: &[f64]) -> b2Vec2 {
    b2Vec2 { x: a[0] as f32, y: a[1] as f32 }
}

impl World {
    unsafe fn new(scene: *const sb_scene, native_springs: bool, substeps: i32) -> Result<World, String> {
        let s = &*scene;
        let mut def = b2DefaultWorldDef();
        def.gravity = vec2(&s.gravity);
        def.enableSleep = false;
        def.enableContinuous = false;
        def.maximumLinearSpeed = 1e30; // the default caps speeds (4 m/s times the length unit per... step)
        def.workerCount = 1;
        def.restitutionThreshold = 0.0; // the default bounces only above 1 m/s
        let world = b2CreateWorld(&def);
        let mut bodies = Vec::with_capacity(s.particle_count);
        for p in particles(s) {
            let mut body = b2DefaultBodyDef();
            body.type_ = if p.fixed != 0 { b2BodyType_b2_staticBody } else { b2BodyType_b2_dynamicBody };
            body.position = vec2(&p.x);
            if p.fixed == 0 {
                body.linearVelocity = vec2(&p.v);
            }
            body.linearDamping = 0.0;
            body.angularDamping = 0.0;
            body.enableSleep = false;
            body.motionLocks.angularZ = true;
            bodies.push(b2CreateBody(world, &body));
        }
        if s.collider_count > 0 || s.contact.pairs != 0 {
            add_contacts(world, &bodies, s);
        }
        for (p, id) in particles(s).iter().zip(&bodies) {
            if p.fixed == 0 {
                b2Body_SetMassData(*id, b2MassData { mass: p.mass as f32, center: b2Vec2 { x: 0.0, y: 0.0 }, rotationalInertia: 0.0 });
            }
        }
        if native_springs {
            let ps = particles(s);
            for sp in springs(s) {
                let (a, b) = (sp.a as usize, sp.b as usize);
                if sp.rest < 0.005 {
                    b2DestroyWorld(world);
                    return Err(format!(
                        "box2d3: a distance joint's rest length is at least 5 mm (Box2D's linear slop); spring {a}-{b} has {}",
                        sp.rest
                    ));
                }
                let mass = |i: usize| if ps[i].fixed != 0 { None } else { Some(ps[i].mass) };
                let (hertz, ratio) = joint_spring(sp.k, sp.damping, mass(a), mass(b));
                let mut joint = b2DefaultDistanceJointDef();
                joint.base.bodyIdA = bodies[a];
                joint.base.bodyIdB = bodies[b];
                joint.length = sp.rest as f32;
                joint.enableSpring = true;
                joint.hertz = hertz as f32;
                joint.dampingRatio = ratio as f32;
                joint.enableLimit = false;
                joint.lowerSpringForce = -f32::MAX;
                joint.upperSpringForce = f32::MAX;
                b2CreateDistanceJoint(world, &joint);
            }
        }
        let n = 2 * s.particle_count;
        Ok(World { world, bodies, scene, native_springs, substeps, x: vec![0.0; n], v: vec![0.0; n], f: vec![0.0; n], rigid: false })
    }

    /// The world of a scene of bodies and joints (method revolute_joint).
    unsafe fn new_rigid(scene: *const sb_scene, o: &bodies::JointOptions) -> World {
        let (world, ids) = bodies::build(&*scene, o);
        World { world, bodies: ids, scene, native_springs: false, substeps: o.substeps, x: vec![], v: vec![], f: vec![], rigid: true }
    }

    /// One step of the bodies: b2World_Step, Box2D's checks and float's range watched.
    unsafe fn step_rigid(&mut self, h: f64) -> Result<(), String> {
        FAILED_CHECK.store(std::ptr::null_mut(), Ordering::SeqCst);
        b2World_Step(self.world, h as f32, self.substeps);
        let check = FAILED_CHECK.load(Ordering::SeqCst);
        if !check.is_null() {
            return Err(format!("box2d3: Box2D's check {} failed in a step of {h} s", text(check)));
        }
        for (i, id) in self.bodies.iter().enumerate() {
            let (p, v, w) = (b2Body_GetPosition(*id), b2Body_GetLinearVelocity(*id), b2Body_GetAngularVelocity(*id));
            if ![p.x, p.y, v.x * h as f32, v.y * h as f32, w * h as f32].iter().all(|c| (*c as f64).abs() <= FLOAT_STATE_LIMIT) {
                return Err(format!("box2d3: bodies[{i}]'s state left float's range after a step of {h} s"));
            }
        }
        Ok(())
    }

}

impl Instance for World {
    fn dof(&self) -> usize {
        if self.rigid { 0 } else { 2 * self.bodies.len() }
    }

    unsafe fn read_bodies(&self, out: &mut [sb_body_state]) -> Result<(), String> {
        bodies::read(&self.bodies, out);
        Ok(())
    }

    fn body_count(&self) -> usize {
        if self.rigid { self.bodies.len() } else { 0 }
    }

    unsafe fn read(&self, x: &mut [f64], v: &mut [f64]) {
        for (i, id) in self.bodies.iter().enumerate() {
            let (p, w) = (b2Body_GetPosition(*id), b2Body_GetLinearVelocity(*id));
            x[2 * i] = p.x as f64;
            x[2 * i + 1] = p.y as f64;
            v[2 * i] = w.x as f64;
            v[2 * i + 1] = w.y as f64;
        }
    }

    unsafe fn step(&mut self, h: f64) -> Result<(), String> {
        if self.rigid {
            return self.step_rigid(h);
        }
        let s = &*self.scene;
        if needs_adapter_forces(s, self.native_springs) {
            let (mut x, mut v) = (std::mem::take(&mut self.x), std::mem::take(&mut self.v));
            self.read(&mut x, &mut v);
            adapter_forces(s, self.native_springs, &x, &v, &mut self.f);
            // Box2D asserts (aborts) on a non-finite velocity inside its
            // solver: a force that would take the float state past 1e30
            // ends the run here, as a numeric failure, instead.
            for (i, f) in self.f.iter().enumerate() {
                let m = particles(s)[i / 2].mass;
                if !(v[i].abs() + h * f.abs() / m <= FLOAT_STATE_LIMIT) {
                    (self.x, self.v) = (x, v);
                    return Err(format!("box2d3: particle {}'s velocity would leave float's range ({:e} N on it)", i / 2, f));
                }
            }
            (self.x, self.v) = (x, v);
            for (i, id) in self.bodies.iter().enumerate() {
                if particles(s)[i].fixed == 0 {
                    b2Body_ApplyForceToCenter(*id, vec2(&self.f[2 * i..]), true); // cleared by the step
                }
            }
        }
        FAILED_CHECK.store(std::ptr::null_mut(), Ordering::SeqCst);
        b2World_Step(self.world, h as f32, self.substeps);
        let check = FAILED_CHECK.load(Ordering::SeqCst);
        if !check.is_null() {
            return Err(format!("box2d3: Box2D's check {} failed in a step of {h} s", text(check)));
        }
        for id in &self.bodies {
            let (p, w) = (b2Body_GetPosition(*id), b2Body_GetLinearVelocity(*id));
            // every component compared, so that a NaN fails too (f64::max would skip it)
            if ![p.x, p.y, w.x * h as f32, w.y * h as f32].iter().all(|c| (*c as f64).abs() <= FLOAT_STATE_LIMIT) {
                return Err(format!("box2d3: the state left float's range after a step of {h} s"));
            }
        }
        Ok(())
    }
}

impl Drop for World {
    fn drop(&mut self) {
        unsafe { b2DestroyWorld(self.world) };
    }
}

unsafe extern "C" fn create(
    scene: *const sb_scene,
    method: *const c_char,
    options: *const sb_option,
    option_count: usize,
    out: *mut *mut sb_instance,
    err: *mut c_char,
    err_size: usize,
) -> sb_status {
    create_instance(out, err, err_size, || {
        let s = &*scene;
        if text(method) == "revolute_joint" {
            let o = bodies::joint_options(options, option_count)?;
            if !bodies(s).is_empty() {
                bodies::check_scene(s)?;
                return Ok(World::new_rigid(scene, &o));
            }
            // particles alone: the `forces` mapping, refusing what revolute_joint lacks
            refuse_inexpressible("box2d3", s, RIGID_CAPS, "circle shape")?;
            return World::new(scene, false, o.substeps).map_err(|e| (SB_ERR_UNSUPPORTED, e));
        }
        let native = match native_springs_method("box2d3", method, "distance_joint") {
            Ok(native) => native,
            Err((_, e)) => return Err((SB_ERR_INVALID, format!("{e}; revolute_joint for rigid bodies"))),
        };
        if !bodies(s).is_empty() {
            return Err((SB_ERR_UNSUPPORTED, format!("box2d3: method {} has no rigid bodies (method revolute_joint has)", text(method))));
        }
        let substeps = substeps_option("box2d3", options, option_count)?;
        refuse_inexpressible("box2d3", &*scene, CAPS, "circle shape")?;
        World::new(scene, native, substeps as i32).map_err(|e| (SB_ERR_UNSUPPORTED, e))
    })
}

/// "major.minor.revision" as b2GetVersion() reports it, NUL-terminated, in place.
static VERSION: OnceLock<[u8; 32]> = OnceLock::new();

// The one exported symbol; its first call also routes Box2D's checks to
// note_failed_check.
plugin_entry!({
    unsafe { b2SetAssertFcn(Some(note_failed_check)) };
    let version = VERSION.get_or_init(|| {
        let v = unsafe { b2GetVersion() };
        nul_terminated::<32>(&format!("{}.{}.{}", v.major, v.minor, v.revision))
    });
    EngineParts {
        name: c"box2d3".as_ptr(),
        version: version.as_ptr() as *const c_char,
        precision: if unsafe { b2IsDoublePrecision() } { SB_PRECISION_DOUBLE } else { SB_PRECISION_FLOAT },
        capabilities: CAPS | RIGID_CAPS,
        methods: &METHODS.0,
        create,
        step: step_instance::<World>,
        read_state: read_state_instance::<World>,
        destroy: destroy_instance::<World>,
        pair_methods: &pairs::PAIR_METHODS.0,
        pairs: Some(pairs::pairs),
        read_bodies: Some(read_bodies_instance::<World>),
    }
});
