//! The stepbench plugin ABI in Rust: a field-for-field `#[repr(C)]` mirror
//! of `core/include/stepbench/plugin.h` and `scene.h`, written by hand and
//! checked against the C header by CTest (`abi.rust_layout` compares every
//! struct's size and field offsets as C and Rust compile them), plus the
//! few helpers every Rust plugin needs at the `extern "C"` edge.
#![allow(non_camel_case_types)]

use std::ffi::{c_char, c_int, c_void};
use std::sync::OnceLock;
use std::time::Instant;

pub const SB_ABI_MAJOR: u32 = 1;
pub const SB_ABI_MINOR: u32 = 2;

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
/// The names of the capability bits, in bit order (scene.c's table).
pub const SB_CAP_NAMES: [&str; 13] = [
    "dim2", "dim3", "springs", "spring_damping", "drag", "pinned", "plane_collider", "sphere_collider",
    "box_collider", "sphere_contacts", "restitution", "friction", "pair_query",
];

// ---- scene.h ----------------------------------------------------------------

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct sb_particle {
    pub x: [f64; 3],
    pub v: [f64; 3],
    pub mass: f64,
    pub radius: f64,
    pub fixed: c_int,
}

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct sb_spring {
    pub a: u32,
    pub b: u32,
    pub k: f64,
    pub rest: f64,
    pub damping: f64,
}

pub type sb_collider_type = c_int;
pub const SB_COLLIDER_PLANE: sb_collider_type = 1;
pub const SB_COLLIDER_SPHERE: sb_collider_type = 2;
pub const SB_COLLIDER_BOX: sb_collider_type = 3;

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct sb_collider {
    pub type_: sb_collider_type,
    pub normal: [f64; 3],
    pub offset: f64,
    pub center: [f64; 3],
    pub radius: f64,
    pub inside: c_int,
    pub min: [f64; 3],
    pub max: [f64; 3],
}

pub type sb_contact_mode = c_int;

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct sb_contact_params {
    pub restitution: f64,
    pub friction: f64,
    pub mode: sb_contact_mode,
    pub pairs: c_int,
}

pub type sb_reference_kind = c_int;

#[repr(C)]
pub struct sb_scene {
    pub struct_size: u32,
    pub name: *const c_char,
    pub dim: c_int,
    pub gravity: [f64; 3],
    pub duration: f64,
    pub samples: i64,
    pub particle_count: usize,
    pub particles: *mut sb_particle,
    pub spring_count: usize,
    pub springs: *mut sb_spring,
    pub drag: f64,
    pub collider_count: usize,
    pub colliders: *mut sb_collider,
    pub contact: sb_contact_params,
    pub reference: sb_reference_kind,
}

// ---- plugin.h ---------------------------------------------------------------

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
}

/// A descriptor in a `static`: its pointers are to static data and never
/// written, so sharing it between threads is sound.
#[repr(transparent)]
pub struct StaticEngine(pub sb_engine);
unsafe impl Sync for StaticEngine {}
unsafe impl Send for StaticEngine {}

/// A method table in a `static`, for the same reason.
#[repr(transparent)]
pub struct StaticMethods<const N: usize>(pub [sb_method; N]);
unsafe impl<const N: usize> Sync for StaticMethods<N> {}

/// What a rigid-body engine with sphere contacts expresses of a scene,
/// besides its dimensions: the capabilities every Rust plugin declares.
pub const SB_CAPS_RIGID_BODY_ENGINE: u64 = SB_CAP_SPRINGS
    | SB_CAP_SPRING_DAMPING
    | SB_CAP_DRAG
    | SB_CAP_PINNED
    | SB_CAP_PLANE
    | SB_CAP_SPHERE_COLLIDER
    | SB_CAP_BOX_COLLIDER
    | SB_CAP_SPHERE_CONTACTS
    | SB_CAP_RESTITUTION
    | SB_CAP_FRICTION;

/// Defines the plugin's one exported symbol, `sb_plugin_entry`: the
/// descriptor `engine_descriptor($parts)` builds, made in place on the
/// first call (nothing on the heap outlives an unloaded module); NULL for
/// a host of another ABI major version.
#[macro_export]
macro_rules! plugin_entry {
    ($parts:expr) => {
        static ENGINE: ::std::sync::OnceLock<$crate::StaticEngine> = ::std::sync::OnceLock::new();

        #[no_mangle]
        pub extern "C" fn sb_plugin_entry(host_abi_major: u32, _host_abi_minor: u32) -> *const $crate::sb_engine {
            if host_abi_major != $crate::SB_ABI_MAJOR {
                return ::std::ptr::null();
            }
            &ENGINE.get_or_init(|| $crate::engine_descriptor($parts)).0
        }
    };
}

// ---- helpers at the extern "C" edge ----------------------------------------

/// Writes `message` as one NUL-terminated line into the host's buffer,
/// cut to fit.
///
/// # Safety
/// `err` is NULL or points to `size` writable bytes.
pub unsafe fn write_error(err: *mut c_char, size: usize, message: &str) {
    if err.is_null() || size == 0 {
        return;
    }
    let line: String = message.chars().map(|c| if c == '\n' { ' ' } else { c }).collect();
    let bytes = line.as_bytes();
    let n = bytes.len().min(size - 1);
    std::ptr::copy_nonoverlapping(bytes.as_ptr() as *const c_char, err, n);
    *err.add(n) = 0;
}

/// Runs `body`, turning a panic into SB_ERR_INTERNAL with its message, so
/// no unwind reaches the host (release builds abort on panic anyway).
pub fn guard(err: *mut c_char, size: usize, body: impl FnOnce() -> Result<(), (sb_status, String)>) -> sb_status {
    match std::panic::catch_unwind(std::panic::AssertUnwindSafe(body)) {
        Ok(Ok(())) => SB_OK,
        Ok(Err((status, message))) => {
            unsafe { write_error(err, size, &message) };
            status
        }
        Err(panic) => {
            let what = panic
                .downcast_ref::<&str>()
                .map(|s| s.to_string())
                .or_else(|| panic.downcast_ref::<String>().cloned())
                .unwrap_or_else(|| "unknown panic".into());
            unsafe { write_error(err, size, &format!("internal error: {what}")) };
            SB_ERR_INTERNAL
        }
    }
}

/// The scene's particles, springs and colliders as slices.
///
/// # Safety
/// `scene` is a scene the host passed to `create`, alive until `destroy`.
pub unsafe fn particles(scene: &sb_scene) -> &[sb_particle] {
    if scene.particle_count == 0 { &[] } else { std::slice::from_raw_parts(scene.particles, scene.particle_count) }
}
/// # Safety
/// As for [`particles`].
pub unsafe fn springs(scene: &sb_scene) -> &[sb_spring] {
    if scene.spring_count == 0 { &[] } else { std::slice::from_raw_parts(scene.springs, scene.spring_count) }
}
/// # Safety
/// As for [`particles`].
pub unsafe fn colliders(scene: &sb_scene) -> &[sb_collider] {
    if scene.collider_count == 0 { &[] } else { std::slice::from_raw_parts(scene.colliders, scene.collider_count) }
}

/// What a scene needs of an engine: the Rust twin of `sb_scene_needs`
/// (core/src/scene.c), so a plugin refuses exactly what the host would skip.
///
/// # Safety
/// As for [`particles`].
pub unsafe fn scene_needs(scene: &sb_scene) -> u64 {
    let mut needs = if scene.dim == 2 { SB_CAP_DIM2 } else { SB_CAP_DIM3 };
    if particles(scene).iter().any(|p| p.fixed != 0) {
        needs |= SB_CAP_PINNED;
    }
    if scene.spring_count > 0 {
        needs |= SB_CAP_SPRINGS;
    }
    if springs(scene).iter().any(|s| s.damping > 0.0) {
        needs |= SB_CAP_SPRING_DAMPING;
    }
    if scene.drag > 0.0 {
        needs |= SB_CAP_DRAG;
    }
    for c in colliders(scene) {
        needs |= match c.type_ {
            SB_COLLIDER_PLANE => SB_CAP_PLANE,
            SB_COLLIDER_SPHERE => SB_CAP_SPHERE_COLLIDER,
            _ => SB_CAP_BOX_COLLIDER,
        };
    }
    let contacts = scene.collider_count > 0 || scene.contact.pairs != 0;
    if scene.contact.pairs != 0 {
        needs |= SB_CAP_SPHERE_CONTACTS;
    }
    if contacts && scene.contact.restitution > 0.0 {
        needs |= SB_CAP_RESTITUTION;
    }
    if contacts && scene.contact.friction > 0.0 {
        needs |= SB_CAP_FRICTION;
    }
    needs
}

/// The names of the bits set in `caps`, comma-separated.
pub fn capability_names(caps: u64) -> String {
    SB_CAP_NAMES.iter().enumerate().filter(|(i, _)| caps & (1 << i) != 0).map(|(_, n)| *n).collect::<Vec<_>>().join(", ")
}

// ---- the scene's forces, as the core computes them ----------------------------

/// The spring force on particle a (b gets its negative), the core's
/// `sb_spring_force` (core/src/spring.c) operation for operation:
/// F_a = -(k (|d| - rest) + c (v_a - v_b) . d/|d|) d/|d|, d = x_a - x_b;
/// with rest = 0 and no damping the linear -k d.
pub fn spring_force(sp: &sb_spring, dim: usize, xa: &[f64], xb: &[f64], va: &[f64], vb: &[f64]) -> [f64; 3] {
    let mut d = [0.0; 3];
    for i in 0..dim {
        d[i] = xa[i] - xb[i];
    }
    let mut dd = 0.0;
    for i in 0..dim {
        dd += d[i] * d[i];
    }
    let l = dd.sqrt();
    let mut f = [0.0; 3];
    if sp.rest == 0.0 && sp.damping == 0.0 {
        for i in 0..dim {
            f[i] = -sp.k * d[i];
        }
        return f;
    }
    if !(l > 0.0) {
        return f;
    }
    let mut w_dot_u = 0.0;
    if sp.damping != 0.0 {
        for i in 0..dim {
            w_dot_u += (va[i] - vb[i]) * d[i];
        }
        w_dot_u /= l;
    }
    let magnitude = sp.k * (l - sp.rest) + sp.damping * w_dot_u;
    for i in 0..dim {
        f[i] = -magnitude * d[i] / l;
    }
    f
}

/// Drag and spring forces on every particle (`dim` numbers each), the
/// core's and adapters/common's `sb_adapter_scene_forces`: pinned particles
/// get none.
///
/// # Safety
/// As for [`particles`].
pub unsafe fn scene_forces(scene: &sb_scene, x: &[f64], v: &[f64], force: &mut [f64]) {
    let dim = scene.dim as usize;
    let ps = particles(scene);
    force.iter_mut().for_each(|f| *f = 0.0);
    if scene.drag > 0.0 {
        for (i, p) in ps.iter().enumerate() {
            if p.fixed == 0 {
                for d in 0..dim {
                    force[i * dim + d] = -scene.drag * v[i * dim + d];
                }
            }
        }
    }
    for sp in springs(scene) {
        let (a, b) = (sp.a as usize, sp.b as usize);
        let f = spring_force(sp, dim, &x[a * dim..], &x[b * dim..], &v[a * dim..], &v[b * dim..]);
        for d in 0..dim {
            if ps[a].fixed == 0 {
                force[a * dim + d] += f[d];
            }
            if ps[b].fixed == 0 {
                force[b * dim + d] -= f[d];
            }
        }
    }
}

/// A C string from the host as &str ("" for NULL or non-UTF-8).
///
/// # Safety
/// `s` is NULL or a NUL-terminated string alive for the borrow.
pub unsafe fn text<'a>(s: *const c_char) -> &'a str {
    if s.is_null() { "" } else { std::ffi::CStr::from_ptr(s).to_str().unwrap_or("") }
}

/// The host's options as (name, value) pairs.
///
/// # Safety
/// `options` points to `count` options (or count is 0).
pub unsafe fn options<'a>(options: *const sb_option, count: usize) -> Vec<(&'a str, &'a str)> {
    if count == 0 || options.is_null() {
        return Vec::new();
    }
    std::slice::from_raw_parts(options, count).iter().map(|o| (text(o.name), text(o.value))).collect()
}

/// An option's value as an integer in [lo, hi], or the one-line reason.
pub fn option_count(name: &str, value: &str, lo: usize, hi: usize) -> Result<usize, String> {
    match value.parse::<usize>() {
        Ok(n) if (lo..=hi).contains(&n) => Ok(n),
        _ => Err(format!("option {name}: expected an integer in [{lo}, {hi}], got \"{value}\"")),
    }
}

/// `s` and a NUL in an array of `N = s.len() + 1` bytes, at compile time.
pub const fn nul_terminated<const N: usize>(s: &str) -> [u8; N] {
    let bytes = s.as_bytes();
    let mut out = [0u8; N];
    let mut i = 0;
    while i < bytes.len() && i + 1 < N {
        out[i] = bytes[i];
        i += 1;
    }
    out
}

/// A `*const c_char` to a static NUL-terminated copy of a `const &str`
/// (a library's version constant): no allocation, so nothing outlives the
/// module when the host unloads it.
#[macro_export]
macro_rules! static_c_str {
    ($s:expr) => {{
        const S: &str = $s;
        static BYTES: [u8; S.len() + 1] = $crate::nul_terminated::<{ S.len() + 1 }>(S);
        BYTES.as_ptr() as *const ::std::ffi::c_char
    }};
}

// ---- what every Rust plugin's entry points share ---------------------------

/// The forces an adapter applies this step: springs and drag (`forces`
/// methods: `scene_forces`), or drag alone when the engine's own joints are
/// the springs. Pinned particles get none.
///
/// # Safety
/// As for [`particles`].
pub unsafe fn adapter_forces(scene: &sb_scene, native_springs: bool, x: &[f64], v: &[f64], force: &mut [f64]) {
    if !native_springs {
        scene_forces(scene, x, v, force);
        return;
    }
    let dim = scene.dim as usize;
    let ps = particles(scene);
    for (i, f) in force.iter_mut().enumerate() {
        *f = if ps[i / dim].fixed != 0 { 0.0 } else { -scene.drag * v[i] };
    }
}

/// Does this step need the adapter's forces at all?
pub fn needs_adapter_forces(scene: &sb_scene, native_springs: bool) -> bool {
    scene.drag > 0.0 || (!native_springs && scene.spring_count > 0)
}

/// The host's options as (name, value) pairs, or SB_ERR_INVALID naming the
/// first whose name is not in `known` (and listing those that are).
///
/// # Safety
/// As for [`options`].
pub unsafe fn known_options<'a>(
    engine: &str,
    opts: *const sb_option,
    count: usize,
    known: &[&str],
) -> Result<Vec<(&'a str, &'a str)>, (sb_status, String)> {
    let given = options(opts, count);
    if let Some((name, _)) = given.iter().find(|(name, _)| !known.contains(name)) {
        return Err((SB_ERR_INVALID, format!("{engine}: unknown option \"{name}\" ({})", known.join(", "))));
    }
    Ok(given)
}

/// An option's value as a number in [lo, hi], or the one-line reason.
pub fn option_number(name: &str, value: &str, lo: f64, hi: f64) -> Result<f64, String> {
    match value.parse::<f64>() {
        Ok(x) if x >= lo && x <= hi => Ok(x),
        _ => Err(format!("option {name}: expected a number in [{lo}, {hi}], got \"{value}\"")),
    }
}

/// `substeps=N` (1 .. 1000, default 1), the option every Rust plugin takes.
pub fn substeps_value(value: &str) -> Result<usize, (sb_status, String)> {
    option_count("substeps", value, 1, 1000).map_err(|e| (SB_ERR_INVALID, e))
}

/// The options of a plugin whose only option is `substeps=N`: N, or
/// SB_ERR_INVALID naming the option `engine` does not know.
///
/// # Safety
/// As for [`options`].
pub unsafe fn substeps_option(engine: &str, opts: *const sb_option, count: usize) -> Result<usize, (sb_status, String)> {
    let mut substeps = 1;
    for (_, value) in known_options(engine, opts, count, &["substeps"])? {
        substeps = substeps_value(value)?;
    }
    Ok(substeps)
}

/// Which of a plugin's two dynamics methods `method` names: `forces`
/// (false) or `native`, its engine's own springs (true); SB_ERR_INVALID
/// naming both otherwise.
///
/// # Safety
/// As for [`text`].
pub unsafe fn native_springs_method(engine: &str, method: *const c_char, native: &str) -> Result<bool, (sb_status, String)> {
    match text(method) {
        "forces" => Ok(false),
        name if name == native => Ok(true),
        other => Err((SB_ERR_INVALID, format!("{engine}: no method \"{other}\" (forces, {native})"))),
    }
}

/// `read_state` for a state of `dof` numbers `read` fills: copied into the
/// host's arrays, either of which may be NULL.
///
/// # Safety
/// `x` and `v` are NULL or point to `dof` writable doubles.
pub unsafe fn copy_state(dof: usize, x: *mut f64, v: *mut f64, read: impl FnOnce(&mut [f64], &mut [f64])) {
    let (mut xs, mut vs) = (vec![0.0; dof], vec![0.0; dof]);
    read(&mut xs, &mut vs);
    if !x.is_null() {
        std::ptr::copy_nonoverlapping(xs.as_ptr(), x, dof);
    }
    if !v.is_null() {
        std::ptr::copy_nonoverlapping(vs.as_ptr(), v, dof);
    }
}

/// A plugin's instance, as the entry points below drive it.
pub trait Instance {
    /// Numbers in each of x and v: the scene's dimension per particle.
    fn dof(&self) -> usize;
    /// Positions and velocities now.
    ///
    /// # Safety
    /// The scene given at creation is alive.
    unsafe fn read(&self, x: &mut [f64], v: &mut [f64]);
    /// One step of h; the reason when the step fails (SB_ERR_NUMERIC).
    ///
    /// # Safety
    /// As for [`Instance::read`].
    unsafe fn step(&mut self, h: f64) -> Result<(), String>;
}

/// `create` at the edge: `*out` cleared, the instance `make` returns boxed
/// into it, an error or a panic turned into a status and message.
///
/// # Safety
/// `out` is writable; `err` as for [`write_error`].
pub unsafe fn create_instance<T: Instance>(
    out: *mut *mut sb_instance,
    err: *mut c_char,
    err_size: usize,
    make: impl FnOnce() -> Result<T, (sb_status, String)>,
) -> sb_status {
    *out = std::ptr::null_mut();
    guard(err, err_size, || {
        *out = Box::into_raw(Box::new(make()?)) as *mut sb_instance;
        Ok(())
    })
}

/// The descriptor's `step` for instances of T.
///
/// # Safety
/// `instance` came from [`create_instance`] with this T.
pub unsafe extern "C" fn step_instance<T: Instance>(instance: *mut sb_instance, h: f64, err: *mut c_char, err_size: usize) -> sb_status {
    guard(err, err_size, || (*(instance as *mut T)).step(h).map_err(|e| (SB_ERR_NUMERIC, e)))
}

/// The descriptor's `read_state` for instances of T: either array may be NULL.
///
/// # Safety
/// As for [`step_instance`]; x and v NULL or `dof` doubles each.
pub unsafe extern "C" fn read_state_instance<T: Instance>(instance: *mut sb_instance, x: *mut f64, v: *mut f64) -> sb_status {
    guard(std::ptr::null_mut(), 0, || {
        let instance = &*(instance as *const T);
        copy_state(instance.dof(), x, v, |xs, vs| instance.read(xs, vs));
        Ok(())
    })
}

/// The descriptor's `destroy` for instances of T (its Drop releases the
/// engine's objects).
///
/// # Safety
/// As for [`step_instance`], or NULL.
pub unsafe extern "C" fn destroy_instance<T>(instance: *mut sb_instance) {
    if !instance.is_null() {
        drop(Box::from_raw(instance as *mut T));
    }
}

/// Refuses, with SB_ERR_UNSUPPORTED and a message, a scene that needs a
/// capability outside `caps`, or, in a scene with contacts, what a plugin
/// whose particles are solid `shape`s (a "ball collider", a "circle shape")
/// cannot be: a point particle, or particles inside a sphere collider.
///
/// # Safety
/// As for [`particles`].
pub unsafe fn refuse_inexpressible(engine: &str, scene: &sb_scene, caps: u64, shape: &str) -> Result<(), (sb_status, String)> {
    let lacking = scene_needs(scene) & !caps;
    if lacking != 0 {
        return Err((SB_ERR_UNSUPPORTED, format!("{engine}: cannot express: {}", capability_names(lacking))));
    }
    if scene.collider_count == 0 && scene.contact.pairs == 0 {
        return Ok(());
    }
    if let Some(i) = particles(scene).iter().position(|p| p.radius <= 0.0) {
        let why = format!("{engine}: particle {i} is a point (radius 0); a contact scene needs {shape}s");
        return Err((SB_ERR_UNSUPPORTED, why));
    }
    if let Some(i) = colliders(scene).iter().position(|c| c.type_ == SB_COLLIDER_SPHERE && c.inside != 0) {
        let why = format!("{engine}: colliders[{i}]: particles inside a sphere (a {shape} is solid)");
        return Err((SB_ERR_UNSUPPORTED, why));
    }
    Ok(())
}

// ---- pair queries (ABI 1.1) -------------------------------------------------

/// The exact test every pair method ends with: |c_i - c_j| < r_i + r_j, in
/// double, as the host's brute force computes it.
pub fn spheres_overlap(centers: &[f64], radii: &[f64], dim: usize, i: usize, j: usize) -> bool {
    let d2: f64 = (0..dim).map(|k| (centers[i * dim + k] - centers[j * dim + k]).powi(2)).sum();
    let reach = radii[i] + radii[j];
    d2 < reach * reach
}

/// The axis-aligned box of sphere i, widened for an engine that stores
/// boxes in float: by a relative 1e-6 of the sphere's extent, so that
/// rounding to float never loses an overlapping pair. `lo`, `hi`: `dim`
/// numbers each.
pub fn float_safe_box(centers: &[f64], radii: &[f64], dim: usize, i: usize, lo: &mut [f64], hi: &mut [f64]) {
    let extent: f64 = (0..dim).map(|k| centers[i * dim + k].abs()).sum::<f64>() + radii[i];
    let pad = radii[i] + 1e-6 * extent + 1e-30;
    for k in 0..dim {
        lo[k] = centers[i * dim + k] - pad;
        hi[k] = centers[i * dim + k] + pad;
    }
}

/// The host's pair buffer, filled through its `grow`.
pub struct PairSink {
    out: *mut sb_pair_output,
    /// Pairs the engine's broad phase proposed (the "candidates" counter).
    pub candidates: f64,
    failed: bool,
}

impl PairSink {
    /// # Safety
    /// `out` is the host's output, alive for the query.
    pub unsafe fn new(out: *mut sb_pair_output) -> PairSink {
        PairSink { out, candidates: 0.0, failed: false }
    }

    /// Counts candidate (i, j) and keeps it if the spheres overlap; false
    /// once the host's buffer could not grow (stop the query).
    pub fn offer(&mut self, centers: &[f64], radii: &[f64], dim: usize, i: usize, j: usize) -> bool {
        if self.failed {
            return false;
        }
        self.candidates += 1.0;
        if spheres_overlap(centers, radii, dim, i, j) {
            self.push(i.min(j) as u32, i.max(j) as u32);
        }
        !self.failed
    }

    fn push(&mut self, i: u32, j: u32) {
        unsafe {
            let out = &mut *self.out;
            if out.count == out.capacity {
                let wanted = if out.capacity == 0 { 1024 } else { 2 * out.capacity };
                let grown = match out.grow {
                    Some(grow) => grow(self.out, wanted) == 0,
                    None => false,
                };
                if !grown {
                    self.failed = true;
                    return;
                }
            }
            *out.pairs.add(2 * out.count) = i;
            *out.pairs.add(2 * out.count + 1) = j;
            out.count += 1;
        }
    }

    /// How a pair query ends: build and query times and the candidates
    /// counter on success, SB_ERR_NOMEM when the buffer could not grow.
    pub fn finish(self, n: usize, build_ns: u64, query_ns: u64) -> Result<(), (sb_status, String)> {
        if self.failed {
            return Err((SB_ERR_NOMEM, format!("out of memory for the pairs of {n} spheres")));
        }
        unsafe {
            let out = &mut *self.out;
            out.build_ns = build_ns;
            out.query_ns = query_ns;
            out.counter_count = 1;
            out.counters[0] = sb_counter { name: c"candidates".as_ptr(), value: self.candidates };
        }
        Ok(())
    }
}

/// Nanoseconds since an arbitrary start (the monotonic clock).
pub fn now_ns() -> u64 {
    static START: OnceLock<Instant> = OnceLock::new();
    START.get_or_init(Instant::now).elapsed().as_nanos() as u64
}

/// A pair query as the engine's code receives it from [`answer_pairs`]:
/// the method (one of the plugin's), the dimension, n·dim centres, n radii.
pub struct PairQuery<'a> {
    pub method: &'a str,
    pub dim: usize,
    pub centers: &'a [f64],
    pub radii: &'a [f64],
}

/// The descriptor's `pairs` at the edge: the method and dimension checked
/// against `methods`, `query` run with the host's buffer behind a
/// [`PairSink`] and returning its (build, query) times, the counters set,
/// an error or a panic turned into a status and message.
///
/// # Safety
/// The arguments are the host's, as `sb_pairs_fn` receives them.
#[allow(clippy::too_many_arguments)]
pub unsafe fn answer_pairs(
    engine: &str,
    methods: &[sb_method],
    method: *const c_char,
    n: usize,
    dim: c_int,
    centers: *const f64,
    radii: *const f64,
    out: *mut sb_pair_output,
    err: *mut c_char,
    err_size: usize,
    query: impl FnOnce(PairQuery, &mut PairSink) -> Result<(u64, u64), (sb_status, String)>,
) -> sb_status {
    guard(err, err_size, || {
        let (name, d, c, r) = pair_inputs(engine, method, methods, n, dim, centers, radii)?;
        let mut sink = PairSink::new(out);
        let (build_ns, query_ns) = query(PairQuery { method: name, dim: d, centers: c, radii: r }, &mut sink)?;
        sink.finish(n, build_ns, query_ns)
    })
}

/// A pair query's inputs as slices, its method checked against `methods`
/// and its dimension against the method's SB_CAP_DIM2 / SB_CAP_DIM3 bits.
///
/// # Safety
/// `centers` and `radii` point to n·dim and n doubles (or n is 0).
unsafe fn pair_inputs<'a>(
    engine: &str,
    method: *const c_char,
    methods: &[sb_method],
    n: usize,
    dim: c_int,
    centers: *const f64,
    radii: *const f64,
) -> Result<(&'a str, usize, &'a [f64], &'a [f64]), (sb_status, String)> {
    let name = text(method);
    let Some(m) = methods.iter().find(|m| text(m.name) == name) else {
        let names: Vec<&str> = methods.iter().map(|m| text(m.name)).collect();
        return Err((SB_ERR_INVALID, format!("engine {engine} has no pair method \"{name}\" ({})", names.join(", "))));
    };
    let bit = if dim == 2 { SB_CAP_DIM2 } else { SB_CAP_DIM3 };
    if (dim != 2 && dim != 3) || m.capabilities & bit == 0 {
        return Err((SB_ERR_UNSUPPORTED, format!("pair method {engine}/{name} cannot take a {dim}-D sphere set")));
    }
    let d = dim as usize;
    let (c, r) = if n == 0 {
        (&[][..], &[][..])
    } else {
        (std::slice::from_raw_parts(centers, n * d), std::slice::from_raw_parts(radii, n))
    };
    Ok((name, d, c, r))
}

/// The entry points and tables of a dynamics plugin, with its pair
/// queries if it has any (no mesh queries).
pub struct EngineParts {
    pub name: *const c_char,
    pub version: *const c_char,
    pub precision: sb_precision,
    pub capabilities: u64,
    pub methods: &'static [sb_method],
    pub create: sb_create_fn,
    pub step: sb_step_fn,
    pub read_state: sb_read_state_fn,
    pub destroy: sb_destroy_fn,
    pub pair_methods: &'static [sb_method],
    pub pairs: Option<sb_pairs_fn>,
}

/// A descriptor of this ABI version from its parts: the versions and
/// struct size filled in, no counters or mesh queries.
pub fn engine_descriptor(parts: EngineParts) -> StaticEngine {
    StaticEngine(sb_engine {
        abi_major: SB_ABI_MAJOR,
        abi_minor: SB_ABI_MINOR,
        struct_size: std::mem::size_of::<sb_engine>() as u32,
        name: parts.name,
        version: parts.version,
        precision: parts.precision,
        capabilities: parts.capabilities,
        method_count: parts.methods.len() as u32,
        methods: parts.methods.as_ptr(),
        create: Some(parts.create),
        step: Some(parts.step),
        read_state: Some(parts.read_state),
        destroy: Some(parts.destroy),
        counters: None,
        pair_method_count: parts.pair_methods.len() as u32,
        pair_methods: if parts.pair_methods.is_empty() { std::ptr::null() } else { parts.pair_methods.as_ptr() },
        pairs: parts.pairs,
        mesh_method_count: 0,
        mesh_methods: std::ptr::null(),
        mesh_pairs: None,
    })
}
