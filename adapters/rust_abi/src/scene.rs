//! The mirror of `core/include/stepbench/scene.h`, field for field (checked
//! by `abi.rust_layout` as plugin.rs is), and the scene's particle, spring
//! and collider arrays as slices: how every plugin reads the scene the host
//! gives `create`.

use std::ffi::{c_char, c_int};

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

pub type sb_shape_type = c_int;
pub const SB_SHAPE_NONE: sb_shape_type = 0;
pub const SB_SHAPE_SPHERE: sb_shape_type = 1;
pub const SB_SHAPE_BOX: sb_shape_type = 2;
pub const SB_SHAPE_CAPSULE: sb_shape_type = 3;

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct sb_shape {
    pub type_: sb_shape_type,
    pub radius: f64,
    pub half_extents: [f64; 3],
    pub half_length: f64,
}

/// A rigid body (ABI 1.3): q is (w, x, y, z), body to world; omega is in
/// the WORLD frame; the inertia is principal in `inertia_frame`.
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct sb_body {
    pub mass: f64,
    pub inertia: [f64; 3],
    pub inertia_frame: [f64; 4],
    pub shape: sb_shape,
    pub x: [f64; 3],
    pub q: [f64; 4],
    pub v: [f64; 3],
    pub omega: [f64; 3],
}

pub type sb_joint_type = c_int;
pub const SB_JOINT_HINGE: sb_joint_type = 1;
pub const SB_JOINT_BALL: sb_joint_type = 2;
/// The index standing for the world in `sb_joint::b`.
pub const SB_WORLD: u32 = u32::MAX;

#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct sb_joint {
    pub type_: sb_joint_type,
    pub a: u32,
    pub b: u32,
    pub anchor: [f64; 3],
    pub axis: [f64; 3],
}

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
    // ABI 1.3
    pub body_count: usize,
    pub bodies: *mut sb_body,
    pub joint_count: usize,
    pub joints: *mut sb_joint,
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
/// # Safety
/// As for [`particles`]; the scene's `struct_size` covers the ABI 1.3 fields
/// (a host of 1.2 gives none: empty).
pub unsafe fn bodies(scene: &sb_scene) -> &[sb_body] {
    if !covers_rigid(scene) || scene.body_count == 0 { &[] } else { std::slice::from_raw_parts(scene.bodies, scene.body_count) }
}
/// # Safety
/// As for [`bodies`].
pub unsafe fn joints(scene: &sb_scene) -> &[sb_joint] {
    if !covers_rigid(scene) || scene.joint_count == 0 { &[] } else { std::slice::from_raw_parts(scene.joints, scene.joint_count) }
}
fn covers_rigid(scene: &sb_scene) -> bool {
    scene.struct_size as usize >= std::mem::size_of::<sb_scene>()
}
