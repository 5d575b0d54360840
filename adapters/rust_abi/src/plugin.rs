//! The mirror of `core/include/stepbench/plugin.h`, field for field: the ABI
//! versions, the status codes, precisions and capability bits, and the
//! structs and function types of the descriptor (`sb_engine`) and its
//! queries. Written by hand; CTest's `abi.rust_layout` compares every size
//! and offset with the C header's, so a field changes here exactly when it
//! changes there (and, as there, only at the end of a struct).

use std::ffi::{c_char, c_int, c_void};

use crate::scene::sb_scene;

pub const SB_ABI_MAJOR: u32 = 1;
pub const SB_ABI_MINOR: u32 = 3;

pub type sb_status = c_int;
pub const SB_OK: sb_status = 0;
pub const SB_ERR_INVALID: sb_status = 1;
pub const SB_ERR_UNSUPPORTED: sb_status = 2;
pub const SB_ERR_NOMEM: sb_status = 3;
pub const SB_ERR_NUMERIC: sb_status = 4;
pub const SB_ERR_INTERNAL: sb_status = 5;

pub type sb_precision = c_int;
pub const SB_PRECISION_FLOAT: sb_precision = 1;
pub const SB_PRECISION_DOUBLE: sb_precision = 2;

pub const SB_CAP_DIM2: u64 = 1 << 0;
pub const SB_CAP_DIM3: u64 = 1 << 1;
pub const SB_CAP_SPRINGS: u64 = 1 << 2;
pub const SB_CAP_SPRING_DAMPING: u64 = 1 << 3;
pub const SB_CAP_DRAG: u64 = 1 << 4;
pub const SB_CAP_PINNED: u64 = 1 << 5;
pub const SB_CAP_PLANE: u64 = 1 << 6;
pub const SB_CAP_SPHERE_COLLIDER: u64 = 1 << 7;
pub const SB_CAP_BOX_COLLIDER: u64 = 1 << 8;
pub const SB_CAP_SPHERE_CONTACTS: u64 = 1 << 9;
pub const SB_CAP_RESTITUTION: u64 = 1 << 10;
pub const SB_CAP_FRICTION: u64 = 1 << 11;
pub const SB_CAP_PAIR_QUERY: u64 = 1 << 12;
pub const SB_CAP_RIGID_BODIES: u64 = 1 << 13;
pub const SB_CAP_HINGE_JOINTS: u64 = 1 << 14;
pub const SB_CAP_BALL_JOINTS: u64 = 1 << 15;
/// The names of the capability bits, in bit order (scene.c's table).
pub const SB_CAP_NAMES: [&str; 16] = [
    "dim2", "dim3", "springs", "spring_damping", "drag", "pinned", "plane_collider", "sphere_collider",
    "box_collider", "sphere_contacts", "restitution", "friction", "pair_query", "rigid_bodies", "hinge_joints",
    "ball_joints",
];

#[repr(C)]
pub struct sb_option {
    pub name: *const c_char,
    pub value: *const c_char,
}

#[repr(C)]
#[derive(Clone, Copy)]
pub struct sb_counter {
    pub name: *const c_char,
    pub value: f64,
}

#[repr(C)]
pub struct sb_method {
    pub name: *const c_char,
    pub description: *const c_char,
    pub order: c_int,
    pub capabilities: u64,
}

/// Opaque to the host; each plugin casts its own state to and from it.
pub type sb_instance = c_void;

#[repr(C)]
pub struct sb_mesh_view {
    pub vertex_count: usize,
    pub triangle_count: usize,
    pub vertices: *const f64,
    pub triangles: *const u32,
}

#[repr(C)]
pub struct sb_pair_output {
    pub pairs: *mut u32,
    pub count: usize,
    pub capacity: usize,
    pub grow: Option<unsafe extern "C" fn(out: *mut sb_pair_output, capacity: usize) -> c_int>,
    pub build_ns: u64,
    pub query_ns: u64,
    pub counter_count: usize,
    pub counters: [sb_counter; 8],
}

pub type sb_create_fn = unsafe extern "C" fn(
    scene: *const sb_scene,
    method: *const c_char,
    options: *const sb_option,
    option_count: usize,
    out: *mut *mut sb_instance,
    err: *mut c_char,
    err_size: usize,
) -> sb_status;
pub type sb_step_fn =
    unsafe extern "C" fn(instance: *mut sb_instance, h: f64, err: *mut c_char, err_size: usize) -> sb_status;
pub type sb_read_state_fn =
    unsafe extern "C" fn(instance: *mut sb_instance, positions: *mut f64, velocities: *mut f64) -> sb_status;
pub type sb_destroy_fn = unsafe extern "C" fn(instance: *mut sb_instance);
pub type sb_counters_fn =
    unsafe extern "C" fn(instance: *mut sb_instance, out: *mut sb_counter, capacity: usize) -> usize;
pub type sb_pairs_fn = unsafe extern "C" fn(
    method: *const c_char,
    n: usize,
    dim: c_int,
    centers: *const f64,
    radii: *const f64,
    out: *mut sb_pair_output,
    err: *mut c_char,
    err_size: usize,
) -> sb_status;
pub type sb_mesh_pairs_fn = unsafe extern "C" fn(
    method: *const c_char,
    a: *const sb_mesh_view,
    b: *const sb_mesh_view,
    out: *mut sb_pair_output,
    err: *mut c_char,
    err_size: usize,
) -> sb_status;

/// A rigid body's state (ABI 1.3), in the frames of the scene's `sb_body`.
#[repr(C)]
#[derive(Clone, Copy, Debug, Default)]
pub struct sb_body_state {
    pub x: [f64; 3],
    pub q: [f64; 4],
    pub v: [f64; 3],
    pub omega: [f64; 3],
}
pub type sb_read_bodies_fn = unsafe extern "C" fn(instance: *mut sb_instance, out: *mut sb_body_state) -> sb_status;

#[repr(C)]
pub struct sb_engine {
    pub abi_major: u32,
    pub abi_minor: u32,
    pub struct_size: u32,
    pub name: *const c_char,
    pub version: *const c_char,
    pub precision: sb_precision,
    pub capabilities: u64,
    pub method_count: u32,
    pub methods: *const sb_method,
    pub create: Option<sb_create_fn>,
    pub step: Option<sb_step_fn>,
    pub read_state: Option<sb_read_state_fn>,
    pub destroy: Option<sb_destroy_fn>,
    pub counters: Option<sb_counters_fn>,
    // ---- ABI 1.1 ----
    pub pair_method_count: u32,
    pub pair_methods: *const sb_method,
    pub pairs: Option<sb_pairs_fn>,
    // ---- ABI 1.2 ----
    pub mesh_method_count: u32,
    pub mesh_methods: *const sb_method,
    pub mesh_pairs: Option<sb_mesh_pairs_fn>,
    // ---- ABI 1.3 ----
    pub read_bodies: Option<sb_read_bodies_fn>,
}
