/* The plugin ABI's layout as C compiles it: every struct's size and each
 * field's offset, one a line. CTest (abi.rust_layout) compares it with the
 * same list printed by the Rust mirror (adapters/rust_abi/src/bin/abi_layout.rs):
 * a field added to plugin.h or scene.h without the mirror changes a size. */
#include <stddef.h>
#include <stdio.h>

#include "stepbench/plugin.h"

#define SIZE(type) printf("%s %zu\n", #type, sizeof(type))
#define FIELD(type, field) printf("%s.%s %zu\n", #type, #field, offsetof(type, field))

int main(void)
{
    printf("SB_ABI_MAJOR %d\nSB_ABI_MINOR %d\nSB_CAP_COUNT %d\n", SB_ABI_MAJOR, SB_ABI_MINOR, SB_CAP_COUNT);
    SIZE(sb_particle);
    FIELD(sb_particle, x);
    FIELD(sb_particle, v);
    FIELD(sb_particle, mass);
    FIELD(sb_particle, radius);
    FIELD(sb_particle, fixed);
    SIZE(sb_spring);
    FIELD(sb_spring, a);
    FIELD(sb_spring, b);
    FIELD(sb_spring, k);
    FIELD(sb_spring, rest);
    FIELD(sb_spring, damping);
    SIZE(sb_collider);
    FIELD(sb_collider, type);
    FIELD(sb_collider, normal);
    FIELD(sb_collider, offset);
    FIELD(sb_collider, center);
    FIELD(sb_collider, radius);
    FIELD(sb_collider, inside);
    FIELD(sb_collider, min);
    FIELD(sb_collider, max);
    SIZE(sb_contact_params);
    FIELD(sb_contact_params, restitution);
    FIELD(sb_contact_params, friction);
    FIELD(sb_contact_params, mode);
    FIELD(sb_contact_params, pairs);
    SIZE(sb_shape);
    FIELD(sb_shape, type);
    FIELD(sb_shape, radius);
    FIELD(sb_shape, half_extents);
    FIELD(sb_shape, half_length);
    SIZE(sb_body);
    FIELD(sb_body, mass);
    FIELD(sb_body, inertia);
    FIELD(sb_body, inertia_frame);
    FIELD(sb_body, shape);
    FIELD(sb_body, x);
    FIELD(sb_body, q);
    FIELD(sb_body, v);
    FIELD(sb_body, omega);
    SIZE(sb_joint);
    FIELD(sb_joint, type);
    FIELD(sb_joint, a);
    FIELD(sb_joint, b);
    FIELD(sb_joint, anchor);
    FIELD(sb_joint, axis);
    SIZE(sb_scene);
    FIELD(sb_scene, struct_size);
    FIELD(sb_scene, name);
    FIELD(sb_scene, dim);
    FIELD(sb_scene, gravity);
    FIELD(sb_scene, duration);
    FIELD(sb_scene, samples);
    FIELD(sb_scene, particle_count);
    FIELD(sb_scene, particles);
    FIELD(sb_scene, spring_count);
    FIELD(sb_scene, springs);
    FIELD(sb_scene, drag);
    FIELD(sb_scene, collider_count);
    FIELD(sb_scene, colliders);
    FIELD(sb_scene, contact);
    FIELD(sb_scene, reference);
    FIELD(sb_scene, body_count);
    FIELD(sb_scene, bodies);
    FIELD(sb_scene, joint_count);
    FIELD(sb_scene, joints);
    SIZE(sb_option);
    FIELD(sb_option, name);
    FIELD(sb_option, value);
    SIZE(sb_counter);
    FIELD(sb_counter, name);
    FIELD(sb_counter, value);
    SIZE(sb_method);
    FIELD(sb_method, name);
    FIELD(sb_method, description);
    FIELD(sb_method, order);
    FIELD(sb_method, capabilities);
    SIZE(sb_mesh_view);
    FIELD(sb_mesh_view, vertex_count);
    FIELD(sb_mesh_view, triangle_count);
    FIELD(sb_mesh_view, vertices);
    FIELD(sb_mesh_view, triangles);
    SIZE(sb_pair_output);
    FIELD(sb_pair_output, pairs);
    FIELD(sb_pair_output, count);
    FIELD(sb_pair_output, capacity);
    FIELD(sb_pair_output, grow);
    FIELD(sb_pair_output, build_ns);
    FIELD(sb_pair_output, query_ns);
    FIELD(sb_pair_output, counter_count);
    FIELD(sb_pair_output, counters);
    SIZE(sb_body_state);
    FIELD(sb_body_state, x);
    FIELD(sb_body_state, q);
    FIELD(sb_body_state, v);
    FIELD(sb_body_state, omega);
    SIZE(sb_engine);
    FIELD(sb_engine, abi_major);
    FIELD(sb_engine, abi_minor);
    FIELD(sb_engine, struct_size);
    FIELD(sb_engine, name);
    FIELD(sb_engine, version);
    FIELD(sb_engine, precision);
    FIELD(sb_engine, capabilities);
    FIELD(sb_engine, method_count);
    FIELD(sb_engine, methods);
    FIELD(sb_engine, create);
    FIELD(sb_engine, step);
    FIELD(sb_engine, read_state);
    FIELD(sb_engine, destroy);
    FIELD(sb_engine, counters);
    FIELD(sb_engine, pair_method_count);
    FIELD(sb_engine, pair_methods);
    FIELD(sb_engine, pairs);
    FIELD(sb_engine, mesh_method_count);
    FIELD(sb_engine, mesh_methods);
    FIELD(sb_engine, mesh_pairs);
    FIELD(sb_engine, read_bodies);
    return 0;
}
