// OBJ loading with tinyobjloader, and generator specifications.
#include "mesh_io.h"

#include <tiny_obj_loader.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <map>
#include <string>

extern "C" int sb_mesh_load_obj(const char *path, sb_mesh *mesh, char *err, size_t err_size)
{
    *mesh = sb_mesh{};
    try {
        tinyobj::attrib_t attrib;
        std::vector<tinyobj::shape_t> shapes;
        std::vector<tinyobj::material_t> materials;
        std::string warn, error;
        if (!tinyobj::LoadObj(&attrib, &shapes, &materials, &warn, &error, path, nullptr, true)) {
            std::string first = error.substr(0, error.find('\n'));
            std::snprintf(err, err_size, "%s: cannot read OBJ: %s", path, first.empty() ? "unknown error" : first.c_str());
            return -1;
        }
        size_t triangles = 0;
        for (const auto &s : shapes)
            triangles += s.mesh.indices.size() / 3;
        const size_t vertices = attrib.vertices.size() / 3;
        if (triangles == 0) {
            std::snprintf(err, err_size, "%s: no triangles in the OBJ file", path);
            return -1;
        }
        mesh->vertices = static_cast<double *>(std::malloc(sizeof(double) * 3 * vertices));
        mesh->triangles = static_cast<uint32_t *>(std::malloc(sizeof(uint32_t) * 3 * triangles));
        if (!mesh->vertices || !mesh->triangles) {
            sb_mesh_free(mesh);
            std::snprintf(err, err_size, "%s: out of memory for %zu triangles", path, triangles);
            return -1;
        }
        for (size_t i = 0; i < 3 * vertices; ++i) {
            mesh->vertices[i] = attrib.vertices[i];
            if (!std::isfinite(mesh->vertices[i])) {
                sb_mesh_free(mesh);
                std::snprintf(err, err_size, "%s: vertex %zu is not finite", path, i / 3 + 1);
                return -1;
            }
        }
        size_t t = 0;
        for (const auto &s : shapes)
            for (const auto &index : s.mesh.indices) {
                if (index.vertex_index < 0 || (size_t)index.vertex_index >= vertices) {
                    sb_mesh_free(mesh);
                    std::snprintf(err, err_size, "%s: a face refers to vertex %d of %zu", path, index.vertex_index + 1,
                                  vertices);
                    return -1;
                }
                mesh->triangles[t++] = (uint32_t)index.vertex_index;
            }
        mesh->vertex_count = vertices;
        mesh->triangle_count = triangles;
        return 0;
    } catch (...) {
        sb_mesh_free(mesh);
        std::snprintf(err, err_size, "%s: cannot read OBJ (exception in the loader)", path);
        return -1;
    }
}

namespace {

bool parse_params(const std::string &text, const std::map<std::string, double> &defaults,
                  std::map<std::string, double> &out, const char *spec, char *err, size_t err_size)
{
    out = defaults;
    size_t pos = 0;
    while (pos < text.size()) {
        const size_t comma = text.find(',', pos), end = comma == std::string::npos ? text.size() : comma;
        const std::string item = text.substr(pos, end - pos), key = item.substr(0, item.find('='));
        if (item.find('=') == std::string::npos || defaults.find(key) == defaults.end()) {
            std::string names;
            for (const auto &d : defaults)
                names += (names.empty() ? "" : ", ") + d.first;
            std::snprintf(err, err_size, "mesh \"%s\": unknown parameter \"%s\" (expected %s)", spec, item.c_str(),
                          names.c_str());
            return false;
        }
        const std::string value = item.substr(item.find('=') + 1);
        char *stop = nullptr;
        const double x = std::strtod(value.c_str(), &stop);
        if (value.empty() || *stop || !std::isfinite(x) || !(x > 0.0 || (key == "noise" && x == 0.0) || key == "seed")) {
            std::snprintf(err, err_size, "mesh \"%s\": %s expects a finite number > 0, got \"%s\"", spec, key.c_str(),
                          value.c_str());
            return false;
        }
        out[key] = x;
        pos = end + 1;
    }
    return true;
}

}  // namespace

extern "C" int sb_mesh_from_spec(const char *spec, sb_mesh *mesh, char *err, size_t err_size)
{
    *mesh = sb_mesh{};
    const std::string s = spec;
    if (s.size() > 4 && s.compare(s.size() - 4, 4, ".obj") == 0)
        return sb_mesh_load_obj(spec, mesh, err, err_size);
    const std::string kind = s.substr(0, s.find(':')), rest = s.find(':') == std::string::npos ? "" : s.substr(s.find(':') + 1);
    std::map<std::string, double> p;
    int rc = -1;
    if (kind == "uv_sphere") {
        if (!parse_params(rest, {{"radius", 1}, {"slices", 32}, {"stacks", 16}}, p, spec, err, err_size))
            return -1;
        rc = sb_mesh_uv_sphere(mesh, p["radius"], (int)p["slices"], (int)p["stacks"]);
    } else if (kind == "torus") {
        if (!parse_params(rest, {{"major", 1}, {"minor", 0.25}, {"n", 48}, {"m", 24}}, p, spec, err, err_size))
            return -1;
        rc = sb_mesh_torus(mesh, p["major"], p["minor"], (int)p["n"], (int)p["m"]);
    } else if (kind == "blob") {
        if (!parse_params(rest, {{"radius", 1}, {"noise", 0.2}, {"seed", 1}, {"slices", 32}, {"stacks", 16}}, p, spec,
                          err, err_size))
            return -1;
        rc = sb_mesh_blob(mesh, p["radius"], p["noise"], (uint64_t)p["seed"], (int)p["slices"], (int)p["stacks"]);
    } else {
        std::snprintf(err, err_size, "mesh \"%s\": expected FILE.obj, uv_sphere:..., torus:... or blob:...", spec);
        return -1;
    }
    if (rc != 0)
        std::snprintf(err, err_size, "mesh \"%s\": needs at least 3 segments around and 2 (sphere) or 3 (torus) across",
                      spec);
    return rc;
}
