/* stepbench harness — meshes from OBJ files (tinyobjloader, a C++ file
 * behind this C interface) and from generator specifications. */
#ifndef STEPBENCH_MESH_IO_H
#define STEPBENCH_MESH_IO_H

#include <stddef.h>

#include "stepbench/mesh.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Reads a Wavefront OBJ (polygons triangulated); 0, or a one-line message.
int sb_mesh_load_obj(const char *path, sb_mesh *mesh, char *err, size_t err_size);

/// A mesh from "FILE.obj" or a generator: "uv_sphere:radius=1,slices=32,stacks=16",
/// "torus:major=1,minor=0.25,n=48,m=24", "blob:radius=1,noise=0.2,seed=1,slices=32,stacks=16"
/// (every parameter optional). 0, or a one-line message naming what is wrong.
int sb_mesh_from_spec(const char *spec, sb_mesh *mesh, char *err, size_t err_size);

#ifdef __cplusplus
}
#endif

#endif
