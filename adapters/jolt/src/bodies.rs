//! Rigid bodies and joints in Jolt (methods `gyro_off`, `gyro_on`): the
//! scene's bodies as dynamic Jolt bodies with their mass and inertia
//! provided, hinges as HingeConstraints and balls as PointConstraints
//! (maximal coordinates, Jolt's sequential-impulse velocity solve and
//! Baumgarte position solve), the world as Body::sFixedToWorld. The Jolt
//! calls are the C++ shim's (shim/jolt_bodies.cpp, its interface
//! shim/jolt_bodies.h, declared again below), which states the step and
//! every default it changes. In a scene with planes or `contact.pairs`
//! each body carries its shape and collides (the shim's head lists every
//! contact setting); otherwise it is a ghost that touches nothing.
//!
//! Options: `substeps=N` (Jolt's collision steps per Update, default 1),
//! `velocity_steps=N` (PhysicsSettings::mNumVelocitySteps, Jolt's default
//! 10), `position_steps=N` (mNumPositionSteps, default 2), `baumgarte=B`
//! (mBaumgarte, default 0.2), `threads=N` (1, the default: the caller's
//! thread alone; N > 1: a JobSystemThreadPool of N - 1 workers beside it).
use std::ffi::{c_char, c_int, c_uint};

use stepbench_abi::*;

#[repr(C)]
pub struct sbj_rigid {
    _private: [u8; 0],
}

#[repr(C)]
struct sbj_rigid_settings {
    gravity: [f64; 3],
    max_bodies: c_uint,
    collision_steps: c_uint,
    velocity_steps: c_uint,
    position_steps: c_uint,
    baumgarte: f64,
    contacts: c_int,
    pairs: c_int,
    friction: f64,
    restitution: f64,
    threads: c_uint,
}

#[repr(C)]
struct sbj_body_def {
    mass: f64,
    inertia: [f64; 3],
    inertia_frame: [f64; 4],
    x: [f64; 3],
    q: [f64; 4],
    v: [f64; 3],
    omega: [f64; 3],
    gyroscopic: c_int,
    shape: c_int,
    radius: f64,
    half_extents: [f64; 3],
    half_length: f64,
}

extern "C" {
    fn sbj_rigid_new(settings: *const sbj_rigid_settings) -> *mut sbj_rigid;
    fn sbj_rigid_free(w: *mut sbj_rigid);
    fn sbj_rigid_add_body(w: *mut sbj_rigid, def: *const sbj_body_def) -> c_int;
    fn sbj_rigid_add_hinge(w: *mut sbj_rigid, parent: c_int, child: c_int, anchor: *const f64, axis: *const f64) -> c_int;
    fn sbj_rigid_add_ball(w: *mut sbj_rigid, parent: c_int, child: c_int, anchor: *const f64) -> c_int;
    fn sbj_rigid_add_plane(w: *mut sbj_rigid, normal: *const f64, offset: f64) -> c_int;
    fn sbj_rigid_step(w: *mut sbj_rigid, h: f64, error: *mut c_int) -> c_int;
    fn sbj_rigid_read(w: *const sbj_rigid, body: c_int, x: *mut f64, q: *mut f64, v: *mut f64, omega: *mut f64);
}

/// What the rigid-body methods express: 3-D bodies, hinges and balls ...
pub const JOINTED_CAPS: u64 = SB_CAP_DIM3 | SB_CAP_RIGID_BODIES | SB_CAP_HINGE_JOINTS | SB_CAP_BALL_JOINTS;
/// ... and their contacts (shim/jolt_bodies.cpp): spheres, boxes and
/// capsules on the scene's planes and on each other, with Coulomb friction
/// and restitution.
pub const RIGID_CAPS: u64 = JOINTED_CAPS | SB_CAP_PLANE | SB_CAP_SPHERE_CONTACTS | SB_CAP_FRICTION | SB_CAP_RESTITUTION;

/// The rigid-body methods' settings: the gyroscopic flag (the method's
/// name) and the solver's options, Jolt's defaults unless given.
#[derive(Clone, Copy, Debug)]
pub struct RigidOptions {
    pub gyroscopic: bool,
    pub substeps: usize,
    pub velocity_steps: usize,
    pub position_steps: usize,
    pub baumgarte: f64,
    pub threads: usize,
}

/// The option names the rigid-body methods know.
pub const RIGID_OPTIONS: [&str; 5] = ["substeps", "velocity_steps", "position_steps", "baumgarte", "threads"];

impl RigidOptions {
    /// The options given to method gyro_off/gyro_on, or the one-line reason.
    ///
    /// # Safety
    /// `opts` points to `count` options (or count is 0).
    pub unsafe fn parse(gyroscopic: bool, opts: *const sb_option, count: usize) -> Result<RigidOptions, (sb_status, String)> {
        let mut o = RigidOptions { gyroscopic, substeps: 1, velocity_steps: 10, position_steps: 2, baumgarte: 0.2, threads: 1 };
        let invalid = |e: String| (SB_ERR_INVALID, format!("jolt: {e}"));
        for (name, value) in known_options("jolt", opts, count, &RIGID_OPTIONS)? {
            match name {
                "substeps" => o.substeps = substeps_value(value)?,
                "velocity_steps" => o.velocity_steps = option_count(name, value, 1, 1000).map_err(invalid)?,
                "position_steps" => o.position_steps = option_count(name, value, 0, 1000).map_err(invalid)?,
                "threads" => o.threads = option_count(name, value, 1, 64).map_err(invalid)?,
                _ => o.baumgarte = option_number(name, value, 0.0, 1.0).map_err(invalid)?,
            }
        }
        Ok(o)
    }
}

/// Largest |x|, or |v| h, |omega| h, before the run is ended (Jolt's
/// velocities are float).
const FLOAT_STATE_LIMIT: f64 = 1e30;

/// A scene of rigid bodies and joints in a Jolt PhysicsSystem.
pub struct Rigid {
    world: *mut sbj_rigid,
    count: usize,
}

impl Rigid {
    /// The scene's bodies and joints in Jolt, or SB_ERR_UNSUPPORTED /
    /// SB_ERR_INVALID with the reason.
    ///
    /// # Safety
    /// `scene` is the host's scene, alive until the instance is destroyed.
    pub unsafe fn new(scene: &sb_scene, o: &RigidOptions) -> Result<Rigid, (sb_status, String)> {
        // Particles first: the caps' contact checks are about particles.
        if scene.particle_count > 0 || scene.spring_count > 0 {
            let why = "jolt: rigid bodies beside particles or springs: the rigid-body methods take bodies and joints only, and their contacts";
            return Err((SB_ERR_UNSUPPORTED, why.into()));
        }
        refuse_inexpressible("jolt", scene, RIGID_CAPS, "sphere shape")?;
        let contacts = scene.collider_count > 0 || scene.contact.pairs != 0;
        let bodies = bodies(scene);
        let settings = sbj_rigid_settings {
            gravity: scene.gravity,
            max_bodies: (bodies.len() + scene.collider_count + 16) as c_uint,
            collision_steps: o.substeps as c_uint,
            velocity_steps: o.velocity_steps as c_uint,
            position_steps: o.position_steps as c_uint,
            baumgarte: o.baumgarte,
            contacts: contacts as c_int,
            pairs: (scene.contact.pairs != 0) as c_int,
            friction: scene.contact.friction,
            restitution: scene.contact.restitution,
            threads: o.threads as c_uint,
        };
        let world = sbj_rigid_new(&settings);
        if world.is_null() {
            return Err((SB_ERR_NOMEM, "jolt: Jolt could not make a PhysicsSystem".into()));
        }
        let rigid = Rigid { world, count: bodies.len() };
        for (i, b) in bodies.iter().enumerate() {
            let def = sbj_body_def {
                mass: b.mass,
                inertia: b.inertia,
                inertia_frame: b.inertia_frame,
                x: b.x,
                q: b.q,
                v: b.v,
                omega: b.omega,
                gyroscopic: o.gyroscopic as c_int,
                shape: b.shape.type_ as c_int,
                radius: b.shape.radius,
                half_extents: b.shape.half_extents,
                half_length: b.shape.half_length,
            };
            if sbj_rigid_add_body(world, &def) < 0 {
                return Err((SB_ERR_UNSUPPORTED, format!("jolt: bodies[{i}]: Jolt made no body")));
            }
        }
        for (i, c) in colliders(scene).iter().enumerate() {
            // The caps leave planes alone.
            if c.type_ != SB_COLLIDER_PLANE || sbj_rigid_add_plane(world, c.normal.as_ptr(), c.offset) != 0 {
                return Err((SB_ERR_UNSUPPORTED, format!("jolt: colliders[{i}]: Jolt made no plane")));
            }
        }
        let n = bodies.len() as u32;
        for (i, j) in joints(scene).iter().enumerate() {
            let bad = |what: &str| (SB_ERR_INVALID, format!("jolt: joints[{i}]: {what}"));
            if j.a >= n || (j.b != SB_WORLD && j.b >= n) || j.a == j.b {
                return Err(bad("names a missing body or the same body twice"));
            }
            let parent = if j.b == SB_WORLD { -1 } else { j.b as c_int };
            let made = match j.type_ {
                SB_JOINT_HINGE => sbj_rigid_add_hinge(world, parent, j.a as c_int, j.anchor.as_ptr(), j.axis.as_ptr()),
                SB_JOINT_BALL => sbj_rigid_add_ball(world, parent, j.a as c_int, j.anchor.as_ptr()),
                _ => return Err(bad("an unknown joint type")),
            };
            if made < 0 {
                return Err((SB_ERR_UNSUPPORTED, format!("jolt: joints[{i}]: Jolt made no constraint")));
            }
        }
        Ok(rigid)
    }

    pub fn body_count(&self) -> usize {
        self.count
    }

    /// The bodies now, in the scene's frames (Jolt's are the same: q body
    /// to world, world omega, the body origin at the centre of mass).
    ///
    /// # Safety
    /// `out` has body_count states.
    pub unsafe fn read_bodies(&self, out: &mut [sb_body_state]) {
        for (i, s) in out.iter_mut().enumerate() {
            sbj_rigid_read(self.world, i as c_int, s.x.as_mut_ptr(), s.q.as_mut_ptr(), s.v.as_mut_ptr(), s.omega.as_mut_ptr());
        }
    }

    /// One Update(h); the reason when it fails or leaves float's range.
    pub unsafe fn step(&mut self, h: f64) -> Result<(), String> {
        let mut error: c_int = 0;
        if sbj_rigid_step(self.world, h, &mut error) != 0 {
            return Err(format!("jolt: PhysicsSystem::Update failed (EPhysicsUpdateError {error}) in a step of {h} s"));
        }
        let mut states = vec![sb_body_state::default(); self.count];
        self.read_bodies(&mut states);
        for (i, s) in states.iter().enumerate() {
            let ok = s.x.iter().all(|p| p.abs() <= FLOAT_STATE_LIMIT)
                && s.v.iter().chain(&s.omega).all(|w| (w * h).abs() <= FLOAT_STATE_LIMIT)
                && s.q.iter().all(|c| c.is_finite());
            if !ok {
                return Err(format!("jolt: body {i}'s state left float's range (or is not finite) after a step of {h} s"));
            }
        }
        Ok(())
    }
}

impl Drop for Rigid {
    fn drop(&mut self) {
        unsafe { sbj_rigid_free(self.world) };
    }
}

/// Which gyroscopic setting a rigid-body method names, or None.
///
/// # Safety
/// As for [`text`].
pub unsafe fn gyro_method(method: *const c_char) -> Option<bool> {
    match text(method) {
        "gyro_off" => Some(false),
        "gyro_on" => Some(true),
        _ => None,
    }
}
