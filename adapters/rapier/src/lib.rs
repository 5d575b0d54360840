//! Rapier as a stepbench plugin: rapier2d-f64 and rapier3d-f64 (0.36.1,
//! pinned in Cargo.toml) behind the C ABI of core/include/stepbench/plugin.h,
//! through its Rust mirror (adapters/rust_abi). The one exported symbol is
//! `sb_plugin_entry`; every other `extern "C"` function is reached through
//! the descriptor and catches panics at its edge.
use std::ffi::c_char;
use std::sync::OnceLock;

use stepbench_abi::*;

mod d2 {
    use rapier2d_f64 as rapier;
    const DIM: usize = 2;
    fn to_vector(a: &[f64]) -> rapier::math::Vector {
        rapier::math::Vector::new(a[0], a[1])
    }
    fn cuboid(half: &[f64]) -> rapier::prelude::ColliderBuilder {
        rapier::prelude::ColliderBuilder::cuboid(half[0], half[1])
    }
    include!("world.rs");
}

mod d3 {
    use rapier3d_f64 as rapier;
    const DIM: usize = 3;
    fn to_vector(a: &[f64]) -> rapier::math::Vector {
        rapier::math::Vector::new(a[0], a[1], a[2])
    }
    fn cuboid(half: &[f64]) -> rapier::prelude::ColliderBuilder {
        rapier::prelude::ColliderBuilder::cuboid(half[0], half[1], half[2])
    }
    include!("world.rs");
}

enum Instance {
    D2(d2::World),
    D3(d3::World),
}

impl Instance {
    fn dof(&self) -> usize {
        match self {
            Instance::D2(w) => 2 * w.particle_count(),
            Instance::D3(w) => 3 * w.particle_count(),
        }
    }
    fn read(&self, x: &mut [f64], v: &mut [f64]) {
        match self {
            Instance::D2(w) => w.read(x, v),
            Instance::D3(w) => w.read(x, v),
        }
    }
}

const CAPS: u64 = SB_CAP_DIM2
    | SB_CAP_DIM3
    | SB_CAP_SPRINGS
    | SB_CAP_SPRING_DAMPING
    | SB_CAP_DRAG
    | SB_CAP_PINNED
    | SB_CAP_PLANE
    | SB_CAP_SPHERE_COLLIDER
    | SB_CAP_BOX_COLLIDER
    | SB_CAP_SPHERE_CONTACTS
    | SB_CAP_RESTITUTION
    | SB_CAP_FRICTION;

static METHODS: StaticMethods<2> = StaticMethods([
    sb_method {
        name: c"forces".as_ptr(),
        description: c"springs and drag as forces the adapter applies each step; Rapier integrates (symplectic Euler, 1 substep; substeps=N)".as_ptr(),
        order: 1,
        capabilities: CAPS,
    },
    sb_method {
        name: c"spring_joint".as_ptr(),
        description: c"springs as Rapier SpringJoints (implicit, force-based), drag as a force (1 substep; substeps=N)".as_ptr(),
        order: 1,
        capabilities: CAPS,
    },
]);

unsafe extern "C" fn create(
    scene: *const sb_scene,
    method: *const c_char,
    options: *const sb_option,
    option_count: usize,
    out: *mut *mut sb_instance,
    err: *mut c_char,
    err_size: usize,
) -> sb_status {
    *out = std::ptr::null_mut();
    guard(err, err_size, || {
        let native = match text(method) {
            "forces" => false,
            "spring_joint" => true,
            other => return Err((SB_ERR_INVALID, format!("rapier: no method \"{other}\" (forces, spring_joint)"))),
        };
        let substeps = substeps_option("rapier", options, option_count)?;
        let s = &*scene;
        refuse_inexpressible("rapier", s, CAPS, "ball collider")?;
        let instance = match s.dim {
            2 => Instance::D2(d2::World::new(scene, native, substeps)),
            _ => Instance::D3(d3::World::new(scene, native, substeps)),
        };
        *out = Box::into_raw(Box::new(instance)) as *mut sb_instance;
        Ok(())
    })
}

unsafe extern "C" fn step(instance: *mut sb_instance, h: f64, err: *mut c_char, err_size: usize) -> sb_status {
    guard(err, err_size, || {
        let result = match &mut *(instance as *mut Instance) {
            Instance::D2(w) => w.step(h),
            Instance::D3(w) => w.step(h),
        };
        result.map_err(|e| (SB_ERR_NUMERIC, e))
    })
}

unsafe extern "C" fn read_state(instance: *mut sb_instance, x: *mut f64, v: *mut f64) -> sb_status {
    guard(std::ptr::null_mut(), 0, || {
        let instance = &*(instance as *const Instance);
        copy_state(instance.dof(), x, v, |xs, vs| instance.read(xs, vs));
        Ok(())
    })
}

unsafe extern "C" fn destroy(instance: *mut sb_instance) {
    if !instance.is_null() {
        drop(Box::from_raw(instance as *mut Instance));
    }
}

static ENGINE: OnceLock<StaticEngine> = OnceLock::new();

/// The one exported symbol: the descriptor, built on the first call
/// (in place: nothing on the heap outlives an unloaded module).
#[no_mangle]
pub extern "C" fn sb_plugin_entry(host_abi_major: u32, _host_abi_minor: u32) -> *const sb_engine {
    if host_abi_major != SB_ABI_MAJOR {
        return std::ptr::null();
    }
    &ENGINE
        .get_or_init(|| {
            engine_descriptor(EngineParts {
                name: c"rapier".as_ptr(),
                version: static_c_str!(rapier3d_f64::VERSION),
                precision: SB_PRECISION_DOUBLE,
                capabilities: CAPS,
                methods: &METHODS.0,
                create,
                step,
                read_state,
                destroy,
            })
        })
        .0
}
