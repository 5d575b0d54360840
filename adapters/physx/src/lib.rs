//! NVIDIA PhysX as a stepbench plugin: PhysX 5.1.3, built by the physx-sys
//! crate (0.11.5, pinned) from its C++ source, single precision, behind
//! the C ABI through adapters/rust_abi. The scene mapping is in world.rs,
//! the per-process SDK objects in sdk.rs.
use std::ffi::c_char;

use physx_sys::PxSolverType;
use stepbench_abi::*;

mod pairs;
mod sdk;
mod world;

use world::{Settings, World};

const CAPS: u64 = SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAPS_RIGID_BODY_ENGINE;

static METHODS: StaticMethods<2> = StaticMethods([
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
]);

const OPTIONS: [&str; 3] = ["solver", "substeps", "contact_offset"];

/// The method's settings from the host's options.
unsafe fn settings(native_springs: bool, options: *const sb_option, count: usize) -> Result<Settings, (sb_status, String)> {
    let mut settings = Settings { native_springs, solver: PxSolverType::Pgs, substeps: 1, contact_offset: 1e-3 };
    for (name, value) in known_options("physx", options, count, &OPTIONS)? {
        match name {
            "solver" => {
                settings.solver = match value {
                    "pgs" => PxSolverType::Pgs,
                    "tgs" => PxSolverType::Tgs,
                    _ => return Err((SB_ERR_INVALID, format!("option solver: expected pgs or tgs, got \"{value}\""))),
                }
            }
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
        let native = native_springs_method("physx", method, "distance_joint")?;
        let settings = settings(native, options, option_count)?;
        refuse_inexpressible("physx", &*scene, CAPS, "sphere shape")?;
        World::new(scene, settings).map_err(|e| (SB_ERR_UNSUPPORTED, e))
    })
}

// The one exported symbol. The SDK itself is created with the first instance.
plugin_entry!(EngineParts {
    name: c"physx".as_ptr(),
    version: static_c_str!(sdk::PHYSX_VERSION_TEXT),
    precision: SB_PRECISION_FLOAT,
    capabilities: CAPS,
    methods: &METHODS.0,
    create,
    step: step_instance::<World>,
    read_state: read_state_instance::<World>,
    destroy: destroy_instance::<World>,
    pair_methods: &pairs::PAIR_METHODS.0,
    pairs: Some(pairs::pairs),
    read_bodies: None,
});
