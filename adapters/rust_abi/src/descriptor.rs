//! A plugin's descriptor and its one exported symbol: `EngineParts` made
//! into an `sb_engine` of this ABI version (`engine_descriptor`), the
//! `plugin_entry!` macro that exports `sb_plugin_entry`, the capabilities
//! every Rust plugin declares, and what lets descriptors, method tables and
//! version strings live in statics (nothing on the heap outlives a module
//! the host unloads).

use std::ffi::c_char;

use crate::plugin::{
    sb_create_fn, sb_destroy_fn, sb_engine, sb_method, sb_pairs_fn, sb_precision, sb_read_bodies_fn, sb_read_state_fn,
    sb_step_fn,
    SB_ABI_MAJOR, SB_ABI_MINOR, SB_CAP_BOX_COLLIDER, SB_CAP_DRAG, SB_CAP_FRICTION, SB_CAP_PINNED, SB_CAP_PLANE,
    SB_CAP_RESTITUTION, SB_CAP_SPHERE_COLLIDER, SB_CAP_SPHERE_CONTACTS, SB_CAP_SPRINGS, SB_CAP_SPRING_DAMPING,
};

/// The entry points and tables of a dynamics plugin, with its pair
/// queries and rigid bodies if it has them (no mesh queries).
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
    /// ABI 1.3: `read_bodies_instance::<T>` for an engine with rigid bodies.
    pub read_bodies: Option<sb_read_bodies_fn>,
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
        read_bodies: parts.read_bodies,
    })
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
