//! NVIDIA PhysX as a stepbench plugin: PhysX 5.1.3, built by the physx-sys
//! crate (0.11.5, pinned) from its C++ source, single precision, behind
//! the C ABI through adapters/rust_abi. The scene mapping is in world.rs,
//! the per-process SDK objects in sdk.rs, rigid bodies and joints in
//! bodies.rs (maximal coordinates) and articulation.rs (reduced).
use std::ffi::c_char;

use physx_sys::PxSolverType;
use stepbench_abi::*;

mod articulation;
mod bodies;
mod contacts;
mod pairs;
mod sdk;
mod world;

use bodies::{refuse_mix, refuse_particles, Rigid, RigidSettings};
use world::{Settings, World};

const CAPS: u64 = SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAPS_RIGID_BODY_ENGINE;

/// The rigid-body methods: 3-D bodies with hinge and ball joints (a
/// particle scene with no more than that, free particles under gravity,
/// runs as under `forces`) ...
const JOINTED_CAPS: u64 = SB_CAP_DIM3 | SB_CAP_RIGID_BODIES | SB_CAP_HINGE_JOINTS | SB_CAP_BALL_JOINTS;
/// ... and their contacts (contacts.rs): spheres, boxes and capsules on
/// the scene's planes and on each other, with Coulomb friction and
/// restitution.
const RIGID_CAPS: u64 = JOINTED_CAPS | SB_CAP_PLANE | SB_CAP_SPHERE_CONTACTS | SB_CAP_FRICTION | SB_CAP_RESTITUTION;

static METHODS: StaticMethods<5> = StaticMethods([
    sb_method {
        name: c"forces".as_ptr(),
        description: c"springs and drag as forces the adapter applies each step; PhysX integrates (symplectic Euler, float; solver=pgs|tgs, substeps=N position iterations, contact_offset=m)".as_ptr(),
        order: 1,
        capabilities: CAPS,
    },
    sb_method {
        name: c"distance_joint".as_ptr(),
        description: c"springs as PxDistanceJoint springs (min = max = rest, stiffness k, damping c, tolerance 0), drag as a force".as_ptr(),
        order: 1,
        capabilities: CAPS,
    },
    sb_method {
        name: c"gyro_off".as_ptr(),
        description: c"PxRigidDynamic + revolute/spherical joints (maximal), semi-implicit Euler with exp-map rotation, float, gyroscopic term off (PhysX's default); no damping, caps, sleep; solver=pgs|tgs (pgs), substeps=N position iterations (4), velocity_iterations=N (1), threads=N (1: the caller's thread; N > 1: a dispatcher of N workers); contacts (planes, body pairs): patch friction (2 anchors, each row clamped to mu N apart, improved patch friction), average combine, restitution threshold 1e-6 m/s (2 m/s), contact offset 1e-3 m (0.02), rest offset 0, max depenetration velocity 1e18, CCD off; capsules turned from x to y, planes posed from n".as_ptr(),
        order: 1,
        capabilities: RIGID_CAPS,
    },
    sb_method {
        name: c"gyro_on".as_ptr(),
        description: c"PxRigidDynamic + revolute/spherical joints (maximal), semi-implicit Euler with exp-map rotation, float, eENABLE_GYROSCOPIC_FORCES on: explicit gyroscopic step on body-frame L rescaled to keep |L|; no damping, caps, sleep; solver, substeps, velocity_iterations, threads as gyro_off; contacts (planes, body pairs): patch friction (2 anchors, each row clamped to mu N apart, improved patch friction), average combine, restitution threshold 1e-6 m/s (2 m/s), contact offset 1e-3 m (0.02), rest offset 0, max depenetration velocity 1e18, CCD off; capsules turned from x to y, planes posed from n".as_ptr(),
        order: 1,
        capabilities: RIGID_CAPS,
    },
    sb_method {
        name: c"articulation".as_ptr(),
        description: c"PxArticulationReducedCoordinate (reduced coordinates, Featherstone; trees found from the world, free root for a free body), gyroscopic term always on (explicit, in the bias force); no damping, joint friction, caps, sleep; solver, substeps, velocity_iterations, threads as gyro_off; contacts (planes, body pairs): patch friction (2 anchors, each row clamped to mu N apart, improved patch friction), average combine, restitution threshold 1e-6 m/s (2 m/s), contact offset 1e-3 m (0.02), rest offset 0, max depenetration velocity 1e18, CCD off; capsules turned from x to y, planes posed from n".as_ptr(),
        order: 1,
        capabilities: RIGID_CAPS,
    },
]);

const OPTIONS: [&str; 3] = ["solver", "substeps", "contact_offset"];
const RIGID_OPTIONS: [&str; 4] = ["solver", "substeps", "velocity_iterations", "threads"];

/// The solver option's value.
fn solver(value: &str) -> Result<PxSolverType, (sb_status, String)> {
    match value {
        "pgs" => Ok(PxSolverType::Pgs),
        "tgs" => Ok(PxSolverType::Tgs),
        _ => Err((SB_ERR_INVALID, format!("option solver: expected pgs or tgs, got \"{value}\""))),
    }
}

/// A rigid-body method's settings from the host's options: PhysX's
/// defaults (PGS, 4 position and 1 velocity iteration) unless given.
unsafe fn rigid_settings(name: &str, options: *const sb_option, count: usize) -> Result<RigidSettings, (sb_status, String)> {
    let mut settings = RigidSettings {
        articulation: name == "articulation",
        gyroscopic: name == "gyro_on",
        solver: PxSolverType::Pgs,
        position_iterations: 4,
        velocity_iterations: 1,
        threads: 1,
    };
    for (option, value) in known_options("physx", options, count, &RIGID_OPTIONS)? {
        match option {
            "solver" => settings.solver = solver(value)?,
            "substeps" => settings.position_iterations = substeps_value(value)?.min(255) as u32,
            "threads" => settings.threads = option_count(option, value, 1, 64).map_err(|e| (SB_ERR_INVALID, e))? as u32,
            _ => {
                settings.velocity_iterations =
                    option_count(option, value, 1, 255).map_err(|e| (SB_ERR_INVALID, e))? as u32
            }
        }
    }
    Ok(settings)
}

/// An instance: particles (world.rs) or rigid bodies (bodies.rs).
pub enum Engine {
    Particles(World),
    Bodies(Rigid),
}

impl Instance for Engine {
    fn dof(&self) -> usize {
        match self {
            Engine::Particles(w) => w.dof(),
            Engine::Bodies(r) => r.dof(),
        }
    }

    unsafe fn read(&self, x: &mut [f64], v: &mut [f64]) {
        if let Engine::Particles(w) = self {
            w.read(x, v)
        }
    }

    unsafe fn step(&mut self, h: f64) -> Result<(), String> {
        match self {
            Engine::Particles(w) => w.step(h),
            Engine::Bodies(r) => r.step(h),
        }
    }

    unsafe fn read_bodies(&self, out: &mut [sb_body_state]) -> Result<(), String> {
        match self {
            Engine::Particles(_) => Err("physx: this instance has no rigid bodies".into()),
            Engine::Bodies(r) => {
                r.read_bodies(out);
                Ok(())
            }
        }
    }

    fn body_count(&self) -> usize {
        match self {
            Engine::Particles(_) => 0,
            Engine::Bodies(r) => r.bodies.len(),
        }
    }
}

/// The method's settings from the host's options.
unsafe fn settings(native_springs: bool, options: *const sb_option, count: usize) -> Result<Settings, (sb_status, String)> {
    let mut settings = Settings { native_springs, solver: PxSolverType::Pgs, substeps: 1, contact_offset: 1e-3 };
    for (name, value) in known_options("physx", options, count, &OPTIONS)? {
        match name {
            "solver" => settings.solver = solver(value)?,
            "substeps" => settings.substeps = substeps_value(value)?.min(255) as u32,
            _ => settings.contact_offset = option_number(name, value, 1e-6, 1.0).map_err(|e| (SB_ERR_INVALID, e))? as f32,
        }
    }
    Ok(settings)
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
        let name = text(method);
        if matches!(name, "gyro_off" | "gyro_on" | "articulation") {
            let settings = rigid_settings(name, options, option_count)?;
            let s = &*scene;
            refuse_particles(s).map_err(|e| (SB_ERR_UNSUPPORTED, e))?;
            refuse_inexpressible("physx", s, RIGID_CAPS, "sphere shape")?;
            if s.body_count == 0 {
                // Particles collide under forces and distance_joint only.
                refuse_inexpressible("physx", s, JOINTED_CAPS, "sphere shape")?;
                // Free particles alone: the particle world, nothing to apply.
                let particles = Settings { native_springs: false, solver: settings.solver, substeps: 1, contact_offset: 1e-3 };
                return World::new(scene, particles).map(Engine::Particles).map_err(|e| (SB_ERR_UNSUPPORTED, e));
            }
            refuse_mix(s).map_err(|e| (SB_ERR_UNSUPPORTED, e))?;
            return Rigid::new(scene, settings).map(Engine::Bodies).map_err(|e| (SB_ERR_UNSUPPORTED, e));
        }
        let native = native_springs_method("physx", method, "distance_joint")
            .map_err(|(st, _)| (st, format!("physx: no method \"{name}\" (forces, distance_joint, gyro_off, gyro_on, articulation)")))?;
        let settings = settings(native, options, option_count)?;
        refuse_inexpressible("physx", &*scene, CAPS, "sphere shape")?;
        World::new(scene, settings).map(Engine::Particles).map_err(|e| (SB_ERR_UNSUPPORTED, e))
    })
}

// The one exported symbol. The SDK itself is created with the first instance.
plugin_entry!(EngineParts {
    name: c"physx".as_ptr(),
    version: static_c_str!(sdk::PHYSX_VERSION_TEXT),
    precision: SB_PRECISION_FLOAT,
    capabilities: CAPS | RIGID_CAPS,
    methods: &METHODS.0,
    create,
    step: step_instance::<Engine>,
    read_state: read_state_instance::<Engine>,
    destroy: destroy_instance::<Engine>,
    pair_methods: &pairs::PAIR_METHODS.0,
    pairs: Some(pairs::pairs),
    read_bodies: Some(read_bodies_instance::<Engine>),
});
