/* Triangle meshes: generators, the triangle-triangle test, mesh queries. */
#include "stepbench/mesh.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "pi.h"

void sb_mesh_free(sb_mesh *m)
{
    free(m->vertices);
    free(m->triangles);
    memset(m, 0, sizeof *m);
}

static int mesh_alloc(sb_mesh *m, size_t vertices, size_t triangles)
{
    memset(m, 0, sizeof *m);
    m->vertices = malloc(sizeof(double) * 3 * (vertices ? vertices : 1));
    m->triangles = malloc(sizeof(uint32_t) * 3 * (triangles ? triangles : 1));
    if (!m->vertices || !m->triangles) {
        sb_mesh_free(m);
        return -1;
    }
    m->vertex_count = vertices;
    m->triangle_count = triangles;
    return 0;
}

/* Grid of (rows x cols) vertices, quads split into two triangles; wrap:
 * columns wrap around (the last column joins the first). */
static void grid_triangles(sb_mesh *m, size_t first_vertex, int rows, int cols, size_t *t)
{
    for (int r = 0; r + 1 < rows; ++r) {
        for (int c = 0; c < cols; ++c) {
            const uint32_t a = (uint32_t)(first_vertex + (size_t)(r * cols + c));
            const uint32_t b = (uint32_t)(first_vertex + (size_t)(r * cols + (c + 1) % cols));
            const uint32_t d = (uint32_t)(first_vertex + (size_t)((r + 1) * cols + c));
            const uint32_t e = (uint32_t)(first_vertex + (size_t)((r + 1) * cols + (c + 1) % cols));
            uint32_t *tri = m->triangles + 3 * (*t);
            tri[0] = a, tri[1] = d, tri[2] = b;
            tri[3] = b, tri[4] = d, tri[5] = e;
            *t += 2;
        }
    }
}

int sb_mesh_uv_sphere(sb_mesh *m, double radius, int slices, int stacks)
{
    if (slices < 3 || stacks < 2)
        return -1;
    /* rings 1 .. stacks-1 and two poles; triangles: fans at the poles and
     * quads between rings */
    const int rings = stacks - 1;
    const size_t vertices = (size_t)(rings * slices) + 2, triangles = (size_t)(2 * slices * (rings - 1) + 2 * slices);
    if (mesh_alloc(m, vertices, triangles) != 0)
        return -1;
    for (int r = 0; r < rings; ++r) {
        const double theta = SB_PI * (double)(r + 1) / (double)stacks;
        for (int c = 0; c < slices; ++c) {
            const double phi = 2.0 * SB_PI * (double)c / (double)slices;
            double *v = m->vertices + 3 * (size_t)(r * slices + c);
            v[0] = radius * sin(theta) * cos(phi);
            v[1] = radius * cos(theta);
            v[2] = radius * sin(theta) * sin(phi);
        }
    }
    const size_t north = (size_t)(rings * slices), south = north + 1;
    m->vertices[3 * north] = 0, m->vertices[3 * north + 1] = radius, m->vertices[3 * north + 2] = 0;
    m->vertices[3 * south] = 0, m->vertices[3 * south + 1] = -radius, m->vertices[3 * south + 2] = 0;
    size_t t = 0;
    grid_triangles(m, 0, rings, slices, &t);
    for (int c = 0; c < slices; ++c) {
        uint32_t *tri = m->triangles + 3 * t;
        tri[0] = (uint32_t)north, tri[1] = (uint32_t)c, tri[2] = (uint32_t)((c + 1) % slices);
        tri[3] = (uint32_t)south, tri[4] = (uint32_t)((rings - 1) * slices + (c + 1) % slices),
        tri[5] = (uint32_t)((rings - 1) * slices + c);
        t += 2;
    }
    m->triangle_count = t;
    return 0;
}

int sb_mesh_torus(sb_mesh *m, double major, double minor, int n, int mm)
{
    if (n < 3 || mm < 3)
        return -1;
    if (mesh_alloc(m, (size_t)(n * mm), (size_t)(2 * n * mm)) != 0)
        return -1;
    for (int i = 0; i < n; ++i) {
        const double u = 2.0 * SB_PI * (double)i / (double)n;
        for (int j = 0; j < mm; ++j) {
            const double w = 2.0 * SB_PI * (double)j / (double)mm;
            double *v = m->vertices + 3 * (size_t)(i * mm + j);
            v[0] = (major + minor * cos(w)) * cos(u);
            v[1] = (major + minor * cos(w)) * sin(u);
            v[2] = minor * sin(w);
        }
    }
    size_t t = 0;
    /* rows wrap too: add the closing row by indexing modulo n */
    for (int i = 0; i < n; ++i) {
        for (int j = 0; j < mm; ++j) {
            const uint32_t a = (uint32_t)(i * mm + j), b = (uint32_t)(i * mm + (j + 1) % mm);
            const uint32_t d = (uint32_t)(((i + 1) % n) * mm + j), e = (uint32_t)(((i + 1) % n) * mm + (j + 1) % mm);
            uint32_t *tri = m->triangles + 3 * t;
            tri[0] = a, tri[1] = d, tri[2] = b;
            tri[3] = b, tri[4] = d, tri[5] = e;
            t += 2;
        }
    }
    return 0;
}

int sb_mesh_blob(sb_mesh *m, double radius, double noise, uint64_t seed, int slices, int stacks)
{
    if (sb_mesh_uv_sphere(m, radius, slices, stacks) != 0)
        return -1;
    uint64_t state = seed;
    for (size_t i = 0; i < m->vertex_count; ++i) {
        /* splitmix64: the same bits on every machine */
        uint64_t z = (state += 0x9E3779B97F4A7C15ull);
        z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
        z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
        z ^= z >> 31;
        const double u = (double)(z >> 11) * 0x1.0p-53; /* [0, 1) */
        const double scale = 1.0 + noise * (2.0 * u - 1.0);
        for (int k = 0; k < 3; ++k)
            m->vertices[3 * i + (size_t)k] *= scale;
    }
    return 0;
}

void sb_mesh_transform(sb_mesh *m, double angle, const double t[3])
{
    const double c = cos(angle), s = sin(angle);
    for (size_t i = 0; i < m->vertex_count; ++i) {
        double *v = m->vertices + 3 * i;
        const double x = c * v[0] - s * v[1], y = s * v[0] + c * v[1];
        v[0] = x + t[0];
        v[1] = y + t[1];
        v[2] += t[2];
    }
}

/* ---- the triangle-triangle test ---------------------------------------- */

/* Signed volume (times 6) of the tetrahedron (a, b, c, d): positive when d
 * is on the side of abc that its counter-clockwise normal points to. */
static double orient3(const double *a, const double *b, const double *c, const double *d)
{
    const double ax = a[0] - d[0], ay = a[1] - d[1], az = a[2] - d[2];
    const double bx = b[0] - d[0], by = b[1] - d[1], bz = b[2] - d[2];
    const double cx = c[0] - d[0], cy = c[1] - d[1], cz = c[2] - d[2];
    return ax * (by * cz - bz * cy) - ay * (bx * cz - bz * cx) + az * (bx * cy - by * cx);
}

static int sign(double x) { return (x > 0.0) - (x < 0.0); }

/* Does the segment pq meet the triangle abc (closed)? Not coplanar case:
 * p and q on opposite sides of (or on) the plane, and the line pq passes
 * inside the triangle: the three volumes (p, q, edge) agree in sign. */
static int segment_meets_triangle(const double *p, const double *q, const double *a, const double *b,
                                  const double *c)
{
    const int sp = sign(orient3(a, b, c, p)), sq = sign(orient3(a, b, c, q));
    if (sp == sq && sp != 0)
        return 0;
    if (sp == 0 && sq == 0)
        return 0; /* coplanar: handled by the 2-D test */
    const int s1 = sign(orient3(p, q, a, b)), s2 = sign(orient3(p, q, b, c)), s3 = sign(orient3(p, q, c, a));
    const int has_pos = s1 > 0 || s2 > 0 || s3 > 0, has_neg = s1 < 0 || s2 < 0 || s3 < 0;
    return !(has_pos && has_neg);
}

static double orient2(const double *a, const double *b, const double *c)
{
    return (a[0] - c[0]) * (b[1] - c[1]) - (a[1] - c[1]) * (b[0] - c[0]);
}

static int segments_meet_2d(const double *p, const double *q, const double *r, const double *s)
{
    const int d1 = sign(orient2(p, q, r)), d2 = sign(orient2(p, q, s)), d3 = sign(orient2(r, s, p)),
              d4 = sign(orient2(r, s, q));
    if (d1 * d2 < 0 && d3 * d4 < 0)
        return 1;
    /* collinear touching cases */
    const double *pts[4][3] = {{p, q, r}, {p, q, s}, {r, s, p}, {r, s, q}};
    const int ds[4] = {d1, d2, d3, d4};
    for (int k = 0; k < 4; ++k) {
        if (ds[k] != 0)
            continue;
        const double *a = pts[k][0], *b = pts[k][1], *c = pts[k][2];
        if (fmin(a[0], b[0]) <= c[0] && c[0] <= fmax(a[0], b[0]) && fmin(a[1], b[1]) <= c[1] && c[1] <= fmax(a[1], b[1]))
            return 1;
    }
    return 0;
}

static int point_in_triangle_2d(const double *p, const double *a, const double *b, const double *c)
{
    const int s1 = sign(orient2(a, b, p)), s2 = sign(orient2(b, c, p)), s3 = sign(orient2(c, a, p));
    const int has_pos = s1 > 0 || s2 > 0 || s3 > 0, has_neg = s1 < 0 || s2 < 0 || s3 < 0;
    return !(has_pos && has_neg);
}

static int coplanar_intersect(const double *const A[3], const double *const B[3])
{
    /* drop the axis along which the plane's normal is largest */
    double u[3], v[3], n[3];
    for (int k = 0; k < 3; ++k) {
        u[k] = A[1][k] - A[0][k];
        v[k] = A[2][k] - A[0][k];
    }
    n[0] = fabs(u[1] * v[2] - u[2] * v[1]);
    n[1] = fabs(u[2] * v[0] - u[0] * v[2]);
    n[2] = fabs(u[0] * v[1] - u[1] * v[0]);
    const int drop = n[0] >= n[1] && n[0] >= n[2] ? 0 : (n[1] >= n[2] ? 1 : 2);
    const int i0 = drop == 0 ? 1 : 0, i1 = drop == 2 ? 1 : 2;
    double a[3][2], b[3][2];
    for (int k = 0; k < 3; ++k) {
        a[k][0] = A[k][i0], a[k][1] = A[k][i1];
        b[k][0] = B[k][i0], b[k][1] = B[k][i1];
    }
    for (int e = 0; e < 3; ++e)
        for (int f = 0; f < 3; ++f)
            if (segments_meet_2d(a[e], a[(e + 1) % 3], b[f], b[(f + 1) % 3]))
                return 1;
    return point_in_triangle_2d(a[0], b[0], b[1], b[2]) || point_in_triangle_2d(b[0], a[0], a[1], a[2]);
}

int sb_triangles_intersect(const double *a0, const double *a1, const double *a2, const double *b0,
                           const double *b1, const double *b2)
{
    const double *const A[3] = {a0, a1, a2}, *const B[3] = {b0, b1, b2};
    /* all of B on one strict side of A's plane (or A of B's): apart */
    const int sb0 = sign(orient3(a0, a1, a2, b0)), sb1 = sign(orient3(a0, a1, a2, b1)), sb2 = sign(orient3(a0, a1, a2, b2));
    if (sb0 == sb1 && sb1 == sb2 && sb0 != 0)
        return 0;
    const int sa0 = sign(orient3(b0, b1, b2, a0)), sa1 = sign(orient3(b0, b1, b2, a1)), sa2 = sign(orient3(b0, b1, b2, a2));
    if (sa0 == sa1 && sa1 == sa2 && sa0 != 0)
        return 0;
    if (sb0 == 0 && sb1 == 0 && sb2 == 0)
        return coplanar_intersect(A, B);
    for (int e = 0; e < 3; ++e) {
        if (segment_meets_triangle(A[e], A[(e + 1) % 3], b0, b1, b2))
            return 1;
        if (segment_meets_triangle(B[e], B[(e + 1) % 3], a0, a1, a2))
            return 1;
    }
    return 0;
}

/* ---- mesh queries -------------------------------------------------------- */

int sb_mesh_tree_build(sb_mesh_tree *t, const sb_mesh *m)
{
    memset(t, 0, sizeof *t);
    t->mesh = m;
    t->centers = malloc(sizeof(double) * 3 * (m->triangle_count ? m->triangle_count : 1));
    t->radii = malloc(sizeof(double) * (m->triangle_count ? m->triangle_count : 1));
    if (!t->centers || !t->radii) {
        sb_mesh_tree_free(t);
        return -1;
    }
    for (size_t i = 0; i < m->triangle_count; ++i) {
        const double *v[3];
        for (int k = 0; k < 3; ++k)
            v[k] = m->vertices + 3 * (size_t)m->triangles[3 * i + (size_t)k];
        /* centre of the triangle's box, radius to the farthest vertex,
         * widened so rounding cannot make it miss a vertex */
        double r = 0.0;
        for (int d = 0; d < 3; ++d)
            t->centers[3 * i + (size_t)d] =
                0.5 * (fmin(v[0][d], fmin(v[1][d], v[2][d])) + fmax(v[0][d], fmax(v[1][d], v[2][d])));
        for (int k = 0; k < 3; ++k) {
            double d2 = 0.0;
            for (int d = 0; d < 3; ++d)
                d2 += (v[k][d] - t->centers[3 * i + (size_t)d]) * (v[k][d] - t->centers[3 * i + (size_t)d]);
            r = fmax(r, sqrt(d2));
        }
        t->radii[i] = r * (1.0 + 1e-9) + 1e-12;
    }
    if (sb_sphere_tree_build(&t->tree, 3, m->triangle_count, t->centers, t->radii) != 0) {
        sb_mesh_tree_free(t);
        return -1;
    }
    return 0;
}

void sb_mesh_tree_free(sb_mesh_tree *t)
{
    sb_sphere_tree_free(&t->tree);
    free(t->centers);
    free(t->radii);
    memset(t, 0, sizeof *t);
}

static int exact(const sb_mesh *a, size_t i, const sb_mesh *b, size_t j)
{
    const double *va = a->vertices, *vb = b->vertices;
    const uint32_t *ta = a->triangles + 3 * i, *tb = b->triangles + 3 * j;
    return sb_triangles_intersect(va + 3 * (size_t)ta[0], va + 3 * (size_t)ta[1], va + 3 * (size_t)ta[2],
                                  vb + 3 * (size_t)tb[0], vb + 3 * (size_t)tb[1], vb + 3 * (size_t)tb[2]);
}

int sb_mesh_intersections(const sb_mesh_tree *a, const sb_mesh_tree *b, sb_pair_list *out, double *candidates)
{
    sb_pair_list cand = {0};
    /* bounding spheres that touch can still hold touching triangles, and
     * the tree's pairs are strict: the radii were widened above */
    if (sb_sphere_tree_cross_pairs(&a->tree, &b->tree, &cand, NULL) != 0) {
        sb_pair_list_free(&cand);
        return -1;
    }
    if (candidates)
        *candidates = (double)cand.count;
    size_t kept = 0;
    for (size_t k = 0; k < cand.count; ++k)
        if (exact(a->mesh, cand.pairs[2 * k], b->mesh, cand.pairs[2 * k + 1])) {
            cand.pairs[2 * kept] = cand.pairs[2 * k];
            cand.pairs[2 * kept + 1] = cand.pairs[2 * k + 1];
            kept++;
        }
    cand.count = kept;
    sb_pair_list_free(out);
    *out = cand;
    return 0;
}

int sb_mesh_intersections_brute(const sb_mesh *a, const sb_mesh *b, sb_pair_list *out)
{
    for (size_t i = 0; i < a->triangle_count; ++i)
        for (size_t j = 0; j < b->triangle_count; ++j)
            if (exact(a, i, b, j)) {
                if (out->count == out->capacity) {
                    const size_t cap = out->capacity ? 2 * out->capacity : 64;
                    uint32_t *p = realloc(out->pairs, sizeof(uint32_t) * 2 * cap);
                    if (!p)
                        return -1;
                    out->pairs = p;
                    out->capacity = cap;
                }
                out->pairs[2 * out->count] = (uint32_t)i;
                out->pairs[2 * out->count + 1] = (uint32_t)j;
                out->count++;
            }
    return 0;
}
