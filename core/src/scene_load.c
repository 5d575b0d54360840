/* Reading and validating scene JSON (jansson).
 *
 * Every field is checked for presence, type and range; an error is one line
 * "FILE: JSON.PATH: expected ..., got ...". The loader knows each object's
 * allowed keys, so a misspelt field is an error rather than a silent default.
 */
#include "stepbench/scene_load.h"

#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "generators.h"
#include "rigid/body_generators.h"
#include "rigid/body_load.h"
#include "scene_fields.h"
#include "stepbench/json_check.h"
#include "stepbench/reference.h"

/* ---- particles, springs, colliders, contact ---------------------------- */

static int read_particles(loader *L, json_t *arr, sb_scene *s)
{
    static const char *const keys[] = {"x", "v", "mass", "radius", "fixed", NULL};
    const size_t n = json_array_size(arr);
    if (n == 0)
        return sb_json_fail(&L->check, "particles", "expected at least one particle, got an empty array");
    s->particles = calloc(n, sizeof(sb_particle));
    if (!s->particles)
        return sb_json_fail(&L->check, "particles", "out of memory for %zu particles", n);
    s->particle_count = n;
    for (size_t i = 0; i < n; ++i) {
        char p[SB_JSON_PATH_MAX];
        json_t *o;
        sb_particle *q = &s->particles[i];
        q->mass = 1.0;
        if (field_element(L, arr, i, "particles", p, &o) || sb_json_check_keys(&L->check, o, p, keys) ||
            field_vector(L, o, p, "x", 1, q->x) || field_vector(L, o, p, "v", 0, q->v) ||
            field_number(L, o, p, "mass", POSITIVE, 0, &q->mass) ||
            field_number(L, o, p, "radius", NONNEGATIVE, 0, &q->radius) ||
            field_bool(L, o, p, "fixed", &q->fixed))
            return -1;
    }
    return 0;
}

static int read_springs(loader *L, json_t *arr, sb_scene *s)
{
    static const char *const keys[] = {"a", "b", "k", "rest", "damping", NULL};
    const size_t n = json_array_size(arr);
    if (n == 0)
        return 0;
    s->springs = calloc(n, sizeof(sb_spring));
    if (!s->springs)
        return sb_json_fail(&L->check, "springs", "out of memory for %zu springs", n);
    s->spring_count = n;
    const long long last = (long long)s->particle_count - 1;
    for (size_t i = 0; i < n; ++i) {
        char p[SB_JSON_PATH_MAX], pb[SB_JSON_PATH_MAX];
        json_t *o;
        long long a = 0, b = 0;
        sb_spring *sp = &s->springs[i];
        if (field_element(L, arr, i, "springs", p, &o) || sb_json_check_keys(&L->check, o, p, keys))
            return -1;
        sb_json_path_key(pb, p, "a");
        json_t *ja = json_object_get(o, "a");
        if (ja && json_is_integer(ja) && (json_integer_value(ja) < 0 || json_integer_value(ja) > last))
            return sb_json_fail(&L->check, pb, "expected a particle index in [0, %lld], got %lld", last,
                        (long long)json_integer_value(ja));
        if (field_integer(L, o, p, "a", 0, last, 1, &a))
            return -1;
        sb_json_path_key(pb, p, "b");
        json_t *jb = json_object_get(o, "b");
        if (jb && json_is_integer(jb) && (json_integer_value(jb) < 0 || json_integer_value(jb) > last))
            return sb_json_fail(&L->check, pb, "expected a particle index in [0, %lld], got %lld", last,
                        (long long)json_integer_value(jb));
        if (field_integer(L, o, p, "b", 0, last, 1, &b))
            return -1;
        if (a == b)
            return sb_json_fail(&L->check, pb, "expected a particle other than a (%lld), got %lld", a, b);
        sp->a = (uint32_t)a;
        sp->b = (uint32_t)b;
        /* Rest length defaults to the initial distance of the two ends. */
        double d2 = 0.0;
        for (int d = 0; d < 3; ++d) {
            const double diff = s->particles[a].x[d] - s->particles[b].x[d];
            d2 += diff * diff;
        }
        sp->rest = sqrt(d2);
        if (field_number(L, o, p, "k", NONNEGATIVE, 1, &sp->k) ||
            field_number(L, o, p, "rest", NONNEGATIVE, 0, &sp->rest) ||
            field_number(L, o, p, "damping", NONNEGATIVE, 0, &sp->damping))
            return -1;
    }
    return 0;
}

static int read_colliders(loader *L, json_t *arr, sb_scene *s)
{
    static const char *const types[] = {"plane", "sphere", "box", NULL};
    static const char *const plane_keys[] = {"type", "normal", "offset", NULL};
    static const char *const sphere_keys[] = {"type", "center", "radius", "inside", NULL};
    static const char *const box_keys[] = {"type", "min", "max", NULL};
    const size_t n = json_array_size(arr);
    if (n == 0)
        return 0;
    s->colliders = calloc(n, sizeof(sb_collider));
    if (!s->colliders)
        return sb_json_fail(&L->check, "colliders", "out of memory for %zu colliders", n);
    s->collider_count = n;
    for (size_t i = 0; i < n; ++i) {
        char p[SB_JSON_PATH_MAX], q[SB_JSON_PATH_MAX];
        json_t *o;
        int type = 0;
        sb_collider *c = &s->colliders[i];
        if (field_element(L, arr, i, "colliders", p, &o) ||
            field_enum(L, o, p, "type", types, 1, &type))
            return -1;
        c->type = (sb_collider_type)(type + 1);
        if (c->type == SB_COLLIDER_PLANE) {
            if (sb_json_check_keys(&L->check, o, p, plane_keys) || field_vector(L, o, p, "normal", 1, c->normal) ||
                field_number(L, o, p, "offset", ANY, 0, &c->offset))
                return -1;
            const double len = sqrt(c->normal[0] * c->normal[0] + c->normal[1] * c->normal[1] +
                                    c->normal[2] * c->normal[2]);
            sb_json_path_key(q, p, "normal");
            if (!(len > 0.0))
                return sb_json_fail(&L->check, q, "expected a non-zero vector, got [0, 0, 0]");
            for (int d = 0; d < 3; ++d)
                c->normal[d] /= len;
        } else if (c->type == SB_COLLIDER_SPHERE) {
            if (sb_json_check_keys(&L->check, o, p, sphere_keys) || field_vector(L, o, p, "center", 1, c->center) ||
                field_number(L, o, p, "radius", POSITIVE, 1, &c->radius) ||
                field_bool(L, o, p, "inside", &c->inside))
                return -1;
        } else {
            if (sb_json_check_keys(&L->check, o, p, box_keys) || field_vector(L, o, p, "min", 1, c->min) ||
                field_vector(L, o, p, "max", 1, c->max))
                return -1;
            if (L->dim == 2) {
                /* a 2-D box is a rectangle: unbounded across the plane */
                c->min[2] = -INFINITY;
                c->max[2] = INFINITY;
            }
            for (int d = 0; d < L->dim; ++d) {
                if (!(c->min[d] < c->max[d])) {
                    sb_json_path_key(q, p, "max");
                    char qi[SB_JSON_PATH_MAX];
                    sb_json_path_index(qi, q, (size_t)d);
                    return sb_json_fail(&L->check, qi, "expected a number > min (%g), got %g", c->min[d],
                                c->max[d]);
                }
            }
        }
    }
    return 0;
}

static int read_contact(loader *L, json_t *o, sb_scene *s)
{
    static const char *const keys[] = {"restitution", "friction", "mode", "pairs", NULL};
    static const char *const modes[] = {"backup", "project", NULL};
    int mode = (int)s->contact.mode;
    if (sb_json_check_keys(&L->check, o, "contact", keys) ||
        field_number(L, o, "contact", "restitution", UNIT, 0, &s->contact.restitution) ||
        field_number(L, o, "contact", "friction", NONNEGATIVE, 0, &s->contact.friction) ||
        field_enum(L, o, "contact", "mode", modes, 0, &mode) ||
        field_bool(L, o, "contact", "pairs", &s->contact.pairs))
        return -1;
    s->contact.mode = (sb_contact_mode)mode;
    return 0;
}

/* ---- generators --------------------------------------------------------- */

typedef enum param_kind { P_REAL, P_INT, P_ENUM } param_kind;

typedef struct param_spec {
    const char *name;
    param_kind kind;
    range r;                       /* P_REAL */
    long long lo, hi;              /* P_INT */
    const char *const *choices;    /* P_ENUM (stored as int) */
    size_t offset;
} param_spec;

static const char *const distributions[] = {"uniform", "clustered", NULL};

#define REAL(s, f, rg) {#f, P_REAL, rg, 0, 0, NULL, offsetof(s, f)}
#define INT(s, f, l, h) {#f, P_INT, ANY, l, h, NULL, offsetof(s, f)}
#define ENUM(s, f, c) {#f, P_ENUM, ANY, 0, 0, c, offsetof(s, f)}
#define LARGE 1000000000000LL /* sizes are checked against memory separately */

static const param_spec chain_specs[] = {
    INT(sb_chain_params, n, 2, LARGE),
    REAL(sb_chain_params, spacing, POSITIVE),
    REAL(sb_chain_params, rest, NONNEGATIVE),
    REAL(sb_chain_params, k, NONNEGATIVE),
    REAL(sb_chain_params, damping, NONNEGATIVE),
    REAL(sb_chain_params, mass, POSITIVE),
    REAL(sb_chain_params, radius, NONNEGATIVE),
    INT(sb_chain_params, stiff_link, 0, LARGE),
    REAL(sb_chain_params, stiff_k, NONNEGATIVE),
    {NULL, P_REAL, ANY, 0, 0, NULL, 0}};

static const param_spec cloth_specs[] = {
    INT(sb_cloth_params, n, 2, 1000000),
    REAL(sb_cloth_params, spacing, POSITIVE),
    REAL(sb_cloth_params, k, NONNEGATIVE),
    REAL(sb_cloth_params, shear_k, NONNEGATIVE),
    REAL(sb_cloth_params, damping, NONNEGATIVE),
    REAL(sb_cloth_params, mass, POSITIVE),
    REAL(sb_cloth_params, height, ANY),
    REAL(sb_cloth_params, radius, NONNEGATIVE),
    {NULL, P_REAL, ANY, 0, 0, NULL, 0}};

static const param_spec cloud_specs[] = {
    INT(sb_cloud_params, n, 1, LARGE),
    INT(sb_cloud_params, seed, 0, 9223372036854775807LL),
    ENUM(sb_cloud_params, distribution, distributions),
    REAL(sb_cloud_params, radius, POSITIVE),
    REAL(sb_cloud_params, radius_spread, BELOW_ONE),
    REAL(sb_cloud_params, neighbours, POSITIVE),
    INT(sb_cloud_params, clusters, 1, LARGE),
    REAL(sb_cloud_params, mass, POSITIVE),
    {NULL, P_REAL, ANY, 0, 0, NULL, 0}};

static const param_spec pyramid_specs[] = {
    INT(sb_pyramid_params, base, 1, 1000),
    REAL(sb_pyramid_params, side, POSITIVE),
    REAL(sb_pyramid_params, gap, NONNEGATIVE),
    REAL(sb_pyramid_params, mass, POSITIVE),
    {NULL, P_REAL, ANY, 0, 0, NULL, 0}};

static const param_spec box_rain_specs[] = {
    INT(sb_box_rain_params, n, 1, 1000000),
    INT(sb_box_rain_params, seed, 0, 9223372036854775807LL),
    REAL(sb_box_rain_params, side, POSITIVE),
    REAL(sb_box_rain_params, width, POSITIVE),
    REAL(sb_box_rain_params, height, ANY),
    REAL(sb_box_rain_params, mass, POSITIVE),
    {NULL, P_REAL, ANY, 0, 0, NULL, 0}};

static int read_params(loader *L, json_t *params, const param_spec *specs, void *out)
{
    const char *keys[16];
    size_t k = 0;
    for (const param_spec *sp = specs; sp->name; ++sp)
        keys[k++] = sp->name;
    keys[k] = NULL;
    if (!params)
        return 0;
    if (sb_json_check_keys(&L->check, params, "params", keys))
        return -1;
    for (const param_spec *sp = specs; sp->name; ++sp) {
        char *field = (char *)out + sp->offset;
        switch (sp->kind) {
        case P_REAL:
            if (field_number(L, params, "params", sp->name, sp->r, 0, (double *)field))
                return -1;
            break;
        case P_INT:
            if (field_integer(L, params, "params", sp->name, sp->lo, sp->hi, 0, (long long *)field))
                return -1;
            break;
        case P_ENUM:
            if (field_enum(L, params, "params", sp->name, sp->choices, 0, (int *)field))
                return -1;
            break;
        }
    }
    return 0;
}

static int run_generator(loader *L, json_t *root, sb_scene *s)
{
    static const char *const generators[] = {"chain", "cloth", "sphere_cloud", "pyramid", "box_rain", NULL};
    int which = 0, rc = 0;
    char msg[384];
    if (field_enum(L, root, "", "generator", generators, 1, &which))
        return -1;
    if (json_object_get(root, "particles"))
        return sb_json_fail(&L->check, "particles", "not allowed with a generator (the generator makes them)");
    if (json_object_get(root, "springs"))
        return sb_json_fail(&L->check, "springs", "not allowed with a generator (the generator makes them)");
    if (json_object_get(root, "bodies"))
        return sb_json_fail(&L->check, "bodies", "not allowed with a generator (the generator makes them)");
    if (json_object_get(root, "joints"))
        return sb_json_fail(&L->check, "joints", "not allowed with a generator");
    json_t *params = field_object(L, root, "", "params", &rc);
    if (rc)
        return -1;
    if (which == 0) {
        sb_chain_params p = sb_chain_params_default();
        if (read_params(L, params, chain_specs, &p))
            return -1;
        if (p.stiff_link > p.n - 2)
            return sb_json_fail(&L->check, "params.stiff_link", "expected a spring index in [0, %lld], got %lld",
                        p.n - 2, p.stiff_link);
        if (p.stiff_k < 0.0)
            p.stiff_k = 1e4 * p.k;
        rc = sb_generate_chain(&p, s, msg, sizeof msg);
    } else if (which == 1) {
        sb_cloth_params p = sb_cloth_params_default();
        if (read_params(L, params, cloth_specs, &p))
            return -1;
        rc = sb_generate_cloth(&p, s, msg, sizeof msg);
    } else if (which == 2) {
        sb_cloud_params p = sb_cloud_params_default();
        if (read_params(L, params, cloud_specs, &p))
            return -1;
        rc = sb_generate_cloud(&p, s, msg, sizeof msg);
    } else if (which == 3) {
        sb_pyramid_params p = sb_pyramid_params_default();
        if (read_params(L, params, pyramid_specs, &p))
            return -1;
        rc = sb_generate_pyramid(&p, s, msg, sizeof msg);
    } else {
        sb_box_rain_params p = sb_box_rain_params_default();
        if (read_params(L, params, box_rain_specs, &p))
            return -1;
        rc = sb_generate_box_rain(&p, s, msg, sizeof msg);
    }
    if (rc)
        return sb_json_fail(&L->check, "params", "%s", msg);
    return 0;
}

/* ---- the scene ---------------------------------------------------------- */

static char *name_from_label(const char *label)
{
    const char *base = strrchr(label, '/');
    base = base ? base + 1 : label;
    size_t len = strlen(base);
    if (len > 5 && strcmp(base + len - 5, ".json") == 0)
        len -= 5;
    char *name = malloc(len + 1);
    if (name) {
        memcpy(name, base, len);
        name[len] = '\0';
    }
    return name;
}

static int read_scene(loader *L, json_t *root, sb_scene *s)
{
    static const char *const keys[] = {"name",   "dim",       "gravity",   "duration",
                                       "samples", "particles", "springs",  "bodies", "joints", "drag",
                                       "colliders", "contact", "reference", "generator",
                                       "params", NULL};
    static const char *const reference_keys[] = {"kind", NULL};
    static const char *const reference_kinds[] = {"auto", "analytic", "none", NULL};
    int rc = 0;
    if (!json_is_object(root))
        return sb_json_fail(&L->check, NULL, "expected a JSON object at the top level, got %s", sb_json_type_name(root));
    if (sb_json_check_keys(&L->check, root, "", keys))
        return -1;

    json_t *jname = json_object_get(root, "name");
    if (jname && !json_is_string(jname))
        return sb_json_fail(&L->check, "name", "expected a string, got %s", sb_json_type_name(jname));
    s->name = jname ? strdup(json_string_value(jname)) : name_from_label(L->check.label);
    if (!s->name)
        return sb_json_fail(&L->check, "name", "out of memory");

    long long dim = 3, samples = s->samples;
    json_t *jdim = json_object_get(root, "dim");
    if (jdim && (!json_is_integer(jdim) ||
                 (json_integer_value(jdim) != 2 && json_integer_value(jdim) != 3))) {
        if (json_is_integer(jdim))
            return sb_json_fail(&L->check, "dim", "expected 2 or 3, got %lld", (long long)json_integer_value(jdim));
        return sb_json_fail(&L->check, "dim", "expected 2 or 3, got %s", sb_json_type_name(jdim));
    }
    if (jdim)
        dim = json_integer_value(jdim);
    s->dim = (int)dim;
    L->dim = s->dim;

    if (field_vector(L, root, "", "gravity", 0, s->gravity) ||
        field_number(L, root, "", "duration", POSITIVE, 1, &s->duration) ||
        field_integer(L, root, "", "samples", 0, 100000000, 0, &samples) ||
        field_number(L, root, "", "drag", NONNEGATIVE, 0, &s->drag))
        return -1;
    if (samples == 1)
        return sb_json_fail(&L->check, "samples", "expected 0 (no samples) or at least 2 (both ends included), got 1");
    s->samples = samples;

    if (json_object_get(root, "generator")) {
        if (run_generator(L, root, s))
            return -1;
    } else {
        if (json_object_get(root, "params"))
            return sb_json_fail(&L->check, "params", "only allowed with a generator");
        /* particles, rigid bodies or both */
        json_t *bodies = field_array(L, root, "bodies", 0, &rc);
        if (rc || (bodies && read_bodies(L, bodies, s)))
            return -1;
        json_t *particles = field_array(L, root, "particles", s->body_count == 0, &rc);
        if (rc || (particles && read_particles(L, particles, s)))
            return -1;
        json_t *joints = field_array(L, root, "joints", 0, &rc);
        if (rc || (joints && read_joints(L, joints, s)))
            return -1;
        json_t *springs = field_array(L, root, "springs", 0, &rc);
        if (rc || (springs && read_springs(L, springs, s)))
            return -1;
    }

    json_t *colliders = field_array(L, root, "colliders", 0, &rc);
    if (rc || (colliders && read_colliders(L, colliders, s)))
        return -1;
    json_t *contact = field_object(L, root, "", "contact", &rc);
    if (rc || (contact && read_contact(L, contact, s)))
        return -1;

    json_t *reference = field_object(L, root, "", "reference", &rc);
    if (rc)
        return -1;
    if (reference) {
        int kind = 0;
        if (sb_json_check_keys(&L->check, reference, "reference", reference_keys) ||
            field_enum(L, reference, "reference", "kind", reference_kinds, 1, &kind))
            return -1;
        s->reference = kind == 2 ? SB_REFERENCE_NONE : SB_REFERENCE_AUTO;
        if (kind == 1) {
            sb_reference ref;
            char why[256];
            if (sb_reference_detect(s, &ref, why, sizeof why) == SB_FORM_NONE)
                return sb_json_fail(&L->check, "reference.kind",
                            "\"analytic\" but the scene has no closed form (%s)", why);
        }
    }
    return 0;
}

int sb_scene_parse(const char *text, size_t length, const char *label, sb_scene *scene,
                   char *err, size_t err_size)
{
    loader L = {{label, err, err_size}, 3};
    *scene = sb_scene_default();
    json_t *root = sb_json_parse(&L.check, text, length);
    if (!root)
        return -1;
    const int rc = read_scene(&L, root, scene);
    json_decref(root);
    if (rc)
        sb_scene_free(scene);
    return rc;
}

int sb_read_text_file(const char *path, char **text_out, size_t *length, char *err, size_t err_size)
{
    *text_out = NULL;
    *length = 0;
    FILE *f = fopen(path, "rb");
    if (!f) {
        snprintf(err, err_size, "%s: cannot open: %s", path, strerror(errno));
        return -1;
    }
    size_t cap = 1 << 16, len = 0;
    char *text = malloc(cap);
    while (text) {
        const size_t got = fread(text + len, 1, cap - 1 - len, f);
        len += got;
        if (len < cap - 1)
            break;
        char *bigger = realloc(text, cap * 2);
        if (!bigger) {
            free(text);
            text = NULL;
            break;
        }
        text = bigger;
        cap *= 2;
    }
    const int read_error = ferror(f);
    fclose(f);
    if (!text || read_error) {
        snprintf(err, err_size, "%s: cannot read: %s", path, text ? "read error" : "out of memory");
        free(text);
        return -1;
    }
    text[len] = '\0';
    *text_out = text;
    *length = len;
    return 0;
}

int sb_scene_load(const char *path, sb_scene *scene, char *err, size_t err_size)
{
    *scene = sb_scene_default();
    char *text;
    size_t len;
    if (sb_read_text_file(path, &text, &len, err, err_size) != 0)
        return -1;
    const int rc = sb_scene_parse(text, len, path, scene, err, err_size);
    free(text);
    return rc;
}
