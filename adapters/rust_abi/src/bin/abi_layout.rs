//! The plugin ABI's layout as the Rust mirror compiles it, in the format of
//! tests/abi_layout.c; CTest (abi.rust_layout) requires the two to agree.
use std::mem::{offset_of, size_of};

use stepbench_abi::*;

macro_rules! size {
    ($t:ty) => {
        println!("{} {}", stringify!($t), size_of::<$t>())
    };
}
macro_rules! field {
    ($t:ty, $f:ident, $name:expr) => {
        println!("{}.{} {}", stringify!($t), $name, offset_of!($t, $f))
    };
}

fn main() {
    println!("SB_ABI_MAJOR {SB_ABI_MAJOR}\nSB_ABI_MINOR {SB_ABI_MINOR}\nSB_CAP_COUNT {}", SB_CAP_NAMES.len());
    size!(sb_particle);
    field!(sb_particle, x, "x");
    field!(sb_particle, v, "v");
    field!(sb_particle, mass, "mass");
    field!(sb_particle, radius, "radius");
    field!(sb_particle, fixed, "fixed");
    size!(sb_spring);
    field!(sb_spring, a, "a");
    field!(sb_spring, b, "b");
    field!(sb_spring, k, "k");
    field!(sb_spring, rest, "rest");
    field!(sb_spring, damping, "damping");
    size!(sb_collider);
    field!(sb_collider, type_, "type");
    field!(sb_collider, normal, "normal");
    field!(sb_collider, offset, "offset");
    field!(sb_collider, center, "center");
    field!(sb_collider, radius, "radius");
    field!(sb_collider, inside, "inside");
    field!(sb_collider, min, "min");
    field!(sb_collider, max, "max");
    size!(sb_contact_params);
    field!(sb_contact_params, restitution, "restitution");
    field!(sb_contact_params, friction, "friction");
    field!(sb_contact_params, mode, "mode");
    field!(sb_contact_params, pairs, "pairs");
    size!(sb_shape);
    field!(sb_shape, type_, "type");
    field!(sb_shape, radius, "radius");
    field!(sb_shape, half_extents, "half_extents");
    field!(sb_shape, half_length, "half_length");
    size!(sb_body);
    field!(sb_body, mass, "mass");
    field!(sb_body, inertia, "inertia");
    field!(sb_body, inertia_frame, "inertia_frame");
    field!(sb_body, shape, "shape");
    field!(sb_body, x, "x");
    field!(sb_body, q, "q");
    field!(sb_body, v, "v");
    field!(sb_body, omega, "omega");
    size!(sb_joint);
    field!(sb_joint, type_, "type");
    field!(sb_joint, a, "a");
    field!(sb_joint, b, "b");
    field!(sb_joint, anchor, "anchor");
    field!(sb_joint, axis, "axis");
    size!(sb_scene);
    field!(sb_scene, struct_size, "struct_size");
    field!(sb_scene, name, "name");
    field!(sb_scene, dim, "dim");
    field!(sb_scene, gravity, "gravity");
    field!(sb_scene, duration, "duration");
    field!(sb_scene, samples, "samples");
    field!(sb_scene, particle_count, "particle_count");
    field!(sb_scene, particles, "particles");
    field!(sb_scene, spring_count, "spring_count");
    field!(sb_scene, springs, "springs");
    field!(sb_scene, drag, "drag");
    field!(sb_scene, collider_count, "collider_count");
    field!(sb_scene, colliders, "colliders");
    field!(sb_scene, contact, "contact");
    field!(sb_scene, reference, "reference");
    field!(sb_scene, body_count, "body_count");
    field!(sb_scene, bodies, "bodies");
    field!(sb_scene, joint_count, "joint_count");
    field!(sb_scene, joints, "joints");
    size!(sb_option);
    field!(sb_option, name, "name");
    field!(sb_option, value, "value");
    size!(sb_counter);
    field!(sb_counter, name, "name");
    field!(sb_counter, value, "value");
    size!(sb_method);
    field!(sb_method, name, "name");
    field!(sb_method, description, "description");
    field!(sb_method, order, "order");
    field!(sb_method, capabilities, "capabilities");
    size!(sb_mesh_view);
    field!(sb_mesh_view, vertex_count, "vertex_count");
    field!(sb_mesh_view, triangle_count, "triangle_count");
    field!(sb_mesh_view, vertices, "vertices");
    field!(sb_mesh_view, triangles, "triangles");
    size!(sb_pair_output);
    field!(sb_pair_output, pairs, "pairs");
    field!(sb_pair_output, count, "count");
    field!(sb_pair_output, capacity, "capacity");
    field!(sb_pair_output, grow, "grow");
    field!(sb_pair_output, build_ns, "build_ns");
    field!(sb_pair_output, query_ns, "query_ns");
    field!(sb_pair_output, counter_count, "counter_count");
    field!(sb_pair_output, counters, "counters");
    size!(sb_body_state);
    field!(sb_body_state, x, "x");
    field!(sb_body_state, q, "q");
    field!(sb_body_state, v, "v");
    field!(sb_body_state, omega, "omega");
    size!(sb_engine);
    field!(sb_engine, abi_major, "abi_major");
    field!(sb_engine, abi_minor, "abi_minor");
    field!(sb_engine, struct_size, "struct_size");
    field!(sb_engine, name, "name");
    field!(sb_engine, version, "version");
    field!(sb_engine, precision, "precision");
    field!(sb_engine, capabilities, "capabilities");
    field!(sb_engine, method_count, "method_count");
    field!(sb_engine, methods, "methods");
    field!(sb_engine, create, "create");
    field!(sb_engine, step, "step");
    field!(sb_engine, read_state, "read_state");
    field!(sb_engine, destroy, "destroy");
    field!(sb_engine, counters, "counters");
    field!(sb_engine, pair_method_count, "pair_method_count");
    field!(sb_engine, pair_methods, "pair_methods");
    field!(sb_engine, pairs, "pairs");
    field!(sb_engine, mesh_method_count, "mesh_method_count");
    field!(sb_engine, mesh_methods, "mesh_methods");
    field!(sb_engine, mesh_pairs, "mesh_pairs");
    field!(sb_engine, read_bodies, "read_bodies");
}
