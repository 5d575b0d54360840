/* The conformance checks of a plugin against its own descriptor
 * (conformance.h). Each check builds what it needs, calls the plugin only
 * through the ABI, and appends one line: what it measured, or what is
 * wrong and where. */
#define _POSIX_C_SOURCE 200809L
#include "conformance.h"

#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "convergence.h"
#include "stepbench/rigid_body.h"
#include "stepbench/scene_load.h"
#include "stepbench/sphere_tree.h"

/* ---- lines ------------------------------------------------------------- */

void sb_conformance_add(sb_conformance *c, const char *check, const char *method, sb_check_result result,
                        const char *fmt, ...)
{
    if (c->count == c->capacity) {
        const size_t capacity = c->capacity ? 2 * c->capacity : 32;
        sb_check_line *grown = realloc(c->lines, capacity * sizeof *grown);
        if (!grown)
            return;
        c->lines = grown;
        c->capacity = capacity;
    }
    sb_check_line *line = &c->lines[c->count++];
    snprintf(line->check, sizeof line->check, "%s", check);
    snprintf(line->method, sizeof line->method, "%s", method ? method : "");
    line->result = result;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(line->figure, sizeof line->figure, fmt, ap);
    va_end(ap);
}

const char *sb_check_result_name(sb_check_result result)
{
    switch (result) {
    case SB_CHECK_PASS: return "pass";
    case SB_CHECK_FAIL: return "FAIL";
    case SB_CHECK_NOTE: return "note";
    case SB_CHECK_SKIP: return "skip";
    }
    return "?";
}

void sb_conformance_free(sb_conformance *c)
{
    free(c->lines);
    memset(c, 0, sizeof *c);
}

/* Appends to a comma-separated list in a fixed buffer. */
static void list_add(char *list, size_t size, const char *item)
{
    const size_t used = strlen(list);
    snprintf(list + used, size - used, "%s%s", used ? ", " : "", item);
}

/* ---- probe scenes: one capability each ---------------------------------- */

/* The scene capabilities a probe exercises (plugin.h bit indices); the
 * dimensions and pair queries are not a scene's content. */
static const unsigned kProbeCaps[] = {2, 3, 4, 5, 6, 7, 8, 9, 10, 11};
#define PROBE_COUNT (sizeof kProbeCaps / sizeof kProbeCaps[0])
#define PROBE_BASE SB_CAP_COUNT /* two free particles under gravity */

static int vector(char *buf, size_t size, int dim, double x, double y, double z)
{
    return dim == 2 ? snprintf(buf, size, "[%.17g, %.17g]", x, y)
                    : snprintf(buf, size, "[%.17g, %.17g, %.17g]", x, y, z);
}

typedef struct text {
    char buf[4096];
    size_t used;
} text;

static void put(text *t, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static void put(text *t, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    const int n = vsnprintf(t->buf + t->used, sizeof t->buf - t->used, fmt, ap);
    va_end(ap);
    if (n > 0)
        t->used += (size_t)n < sizeof t->buf - t->used ? (size_t)n : sizeof t->buf - t->used - 1;
}

static void put_particle(text *t, int dim, const double x[3], const double v[3], double radius, int fixed, int last)
{
    char px[96], pv[96];
    vector(px, sizeof px, dim, x[0], x[1], x[2]);
    vector(pv, sizeof pv, dim, v[0], v[1], v[2]);
    put(t, "{\"x\": %s, \"v\": %s, \"mass\": 1, \"radius\": %g%s}%s", px, pv, radius, fixed ? ", \"fixed\": true" : "",
        last ? "" : ", ");
}

static const char *probe_name(unsigned cap) { return cap == PROBE_BASE ? "base" : sb_capability_name(cap); }

/* A short scene that needs `cap` (and its dimension, and what `cap`
 * implies: a collider for restitution and friction, springs for their
 * damping). Coordinates such as 0.1 are not floats, on purpose (precision). */
static int probe_scene(int dim, unsigned cap, sb_scene *scene)
{
    const unsigned bit = cap == PROBE_BASE ? 0 : 1u << cap;
    const int springs = bit & (SB_CAP_SPRINGS | SB_CAP_SPRING_DAMPING);
    const int surface = bit & (SB_CAP_PLANE | SB_CAP_SPHERE_COLLIDER | SB_CAP_BOX_COLLIDER | SB_CAP_RESTITUTION |
                               SB_CAP_FRICTION);
    const int contacts = bit & SB_CAP_SPHERE_CONTACTS;
    text t = {.used = 0};
    char g[96];
    vector(g, sizeof g, dim, 0, contacts ? 0 : -9.81, 0);
    put(&t, "{\"name\": \"probe_%s_%dd\", \"dim\": %d, \"gravity\": %s, \"duration\": 1, \"samples\": 0, ",
        probe_name(cap), dim, dim, g);
    put(&t, "\"particles\": [");
    if (springs || (bit & SB_CAP_PINNED)) {
        const double a[3] = {0, 2, 0}, b[3] = {1.2, 2, 0.1}, still[3] = {0, 0, 0};
        put_particle(&t, dim, a, still, 0.05, (bit & SB_CAP_PINNED) != 0, 0);
        put_particle(&t, dim, b, still, 0.05, 0, 1);
    } else if (contacts) {
        const double a[3] = {0, 1, 0}, b[3] = {0.5, 1, 0}, va[3] = {1, 0, 0}, vb[3] = {-1, 0, 0};
        put_particle(&t, dim, a, va, 0.1, 0, 0);
        put_particle(&t, dim, b, vb, 0.1, 0, 1);
    } else if (surface) {
        const double a[3] = {0.1, 0.3, 0.2}, b[3] = {-0.4, 0.6, 0.3}, va[3] = {0.5, 0, 0}, vb[3] = {-0.3, 0, 0.1};
        put_particle(&t, dim, a, va, 0.05, 0, 0);
        put_particle(&t, dim, b, vb, 0.05, 0, 1);
    } else {
        const double a[3] = {0.1, 1, 0.2}, b[3] = {-0.4, 1.5, 0.6}, va[3] = {0.3, 0, 0.1}, vb[3] = {-0.7, 0.2, 0.3};
        put_particle(&t, dim, a, va, 0.05, 0, 0);
        put_particle(&t, dim, b, vb, 0.05, 0, 1);
    }
    put(&t, "]");
    if (springs)
        put(&t, ", \"springs\": [{\"a\": 0, \"b\": 1, \"k\": 50, \"rest\": 1, \"damping\": %g}]",
            bit & SB_CAP_SPRING_DAMPING ? 0.5 : 0.0);
    if (bit & SB_CAP_DRAG)
        put(&t, ", \"drag\": 0.2");
    char n[96], c[96], lo[96], hi[96];
    vector(n, sizeof n, dim, 0, 1, 0);
    vector(c, sizeof c, dim, 0, -10, 0);
    vector(lo, sizeof lo, dim, -5, -1, -5);
    vector(hi, sizeof hi, dim, 5, 0, 5);
    if (bit & SB_CAP_SPHERE_COLLIDER)
        put(&t, ", \"colliders\": [{\"type\": \"sphere\", \"center\": %s, \"radius\": 10}]", c);
    else if (bit & SB_CAP_BOX_COLLIDER)
        put(&t, ", \"colliders\": [{\"type\": \"box\", \"min\": %s, \"max\": %s}]", lo, hi);
    else if (surface)
        put(&t, ", \"colliders\": [{\"type\": \"plane\", \"normal\": %s, \"offset\": 0}]", n);
    if (contacts || (bit & (SB_CAP_RESTITUTION | SB_CAP_FRICTION)))
        put(&t, ", \"contact\": {\"restitution\": %g, \"friction\": %g, \"pairs\": %s}",
            bit & SB_CAP_RESTITUTION ? 0.5 : 0.0, bit & SB_CAP_FRICTION ? 0.3 : 0.0, contacts ? "true" : "false");
    put(&t, "}");
    char err[512];
    return sb_scene_parse(t.buf, t.used, "probe", scene, err, sizeof err);
}

static int has_dim(uint64_t caps, int dim) { return (caps & (dim == 2 ? SB_CAP_DIM2 : SB_CAP_DIM3)) != 0; }
static int first_dim(uint64_t caps) { return has_dim(caps, 3) ? 3 : 2; }

/* ---- running an instance ----------------------------------------------- */

/* create, `steps` steps of h, read_state into x and v (particle_count * dim
 * each, may be NULL), destroy. SB_OK, or the failing call's status with
 * "create: ..." / "step k: ..." in err. */
static sb_status run_probe(const sb_engine *e, const char *method, const sb_scene *scene, int steps, double h,
                           double *x, double *v, char *err, size_t err_size)
{
    sb_instance *inst = NULL;
    char why[512] = "";
    sb_status st = e->create(scene, method, NULL, 0, &inst, why, sizeof why);
    if (st != SB_OK || !inst) {
        snprintf(err, err_size, "create: %s (status %d)", why[0] ? why : "no message", (int)st);
        return st != SB_OK ? st : SB_ERR_INTERNAL;
    }
    for (int k = 0; k < steps && st == SB_OK; ++k)
        if ((st = e->step(inst, h, why, sizeof why)) != SB_OK)
            snprintf(err, err_size, "step %d: %s (status %d)", k + 1, why, (int)st);
    if (st == SB_OK && (x || v) && (st = e->read_state(inst, x, v)) != SB_OK)
        snprintf(err, err_size, "read_state: status %d", (int)st);
    e->destroy(inst);
    return st;
}

static size_t dof(const sb_scene *s) { return s->particle_count * (size_t)s->dim; }

static int all_finite(const double *a, size_t n)
{
    for (size_t i = 0; i < n; ++i)
        if (!isfinite(a[i]))
            return 0;
    return 1;
}

/* The contact capabilities bodies have too (plugin_host.c's
 * sb_method_steps_particles): a method that steps particles and rigid
 * bodies may claim them for its bodies alone. */
#define BODY_CONTACT_CAPS                                                                                      \
    (SB_CAP_PLANE | SB_CAP_SPHERE_COLLIDER | SB_CAP_BOX_COLLIDER | SB_CAP_SPHERE_CONTACTS | SB_CAP_RESTITUTION |     \
     SB_CAP_FRICTION)

/* The body probe of such a capability: two balls (r 0.1 m, 1 kg) dropped
 * sliding onto the plane y = 0, or the top of the particle probes' sphere or
 * box collider (friction 0.3 or restitution 0.5 when the
 * capability is theirs), or, for sphere contacts, meeting head on at
 * 0.2 m/s without gravity, 2 cm apart (slow enough for a stiff compliant
 * contact at 1 ms steps): within the probe's 0.2 s both land or meet. */
static int body_probe_scene(int dim, unsigned cap, sb_scene *scene)
{
    const unsigned bit = 1u << cap;
    const int pairs = bit == SB_CAP_SPHERE_CONTACTS;
    text t = {.used = 0};
    char g[96], n[96], xa[96], xb[96], va[96], vb[96];
    vector(g, sizeof g, dim, 0, pairs ? 0 : -9.81, 0);
    vector(n, sizeof n, dim, 0, 1, 0);
    vector(xa, sizeof xa, dim, 0, pairs ? 1 : 0.15, 0);
    vector(xb, sizeof xb, dim, pairs ? 0.22 : 1, pairs ? 1 : 0.3, pairs ? 0 : 0.4);
    vector(va, sizeof va, dim, pairs ? 0.1 : 0.5, 0, 0); /* slow enough for a stiff compliant contact at 1 ms */
    vector(vb, sizeof vb, dim, pairs ? -0.1 : -0.3, 0, 0);
    put(&t, "{\"name\": \"probe_%s_bodies_%dd\", \"dim\": %d, \"gravity\": %s, \"duration\": 1, \"samples\": 0, "
            "\"bodies\": [{\"mass\": 1, \"shape\": {\"type\": \"sphere\", \"radius\": 0.1}, \"x\": %s, \"v\": %s}, "
            "{\"mass\": 1, \"shape\": {\"type\": \"sphere\", \"radius\": 0.1}, \"x\": %s, \"v\": %s}]",
        probe_name(cap), dim, dim, g, xa, va, xb, vb);
    char c[96], lo[96], hi[96];
    vector(c, sizeof c, dim, 0, -10, 0);
    vector(lo, sizeof lo, dim, -5, -1, -5);
    vector(hi, sizeof hi, dim, 5, 0, 5);
    if (bit == SB_CAP_SPHERE_COLLIDER) /* the particle probes' colliders: their tops at y = 0 */
        put(&t, ", \"colliders\": [{\"type\": \"sphere\", \"center\": %s, \"radius\": 10}]", c);
    else if (bit == SB_CAP_BOX_COLLIDER)
        put(&t, ", \"colliders\": [{\"type\": \"box\", \"min\": %s, \"max\": %s}]", lo, hi);
    else if (!pairs)
        put(&t, ", \"colliders\": [{\"type\": \"plane\", \"normal\": %s, \"offset\": 0}]", n);
    put(&t, ", \"contact\": {\"restitution\": %g, \"friction\": %g, \"pairs\": %s}}",
        bit & SB_CAP_RESTITUTION ? 0.5 : 0.0, bit & SB_CAP_FRICTION ? 0.3 : 0.0, pairs ? "true" : "false");
    char err[512];
    return sb_scene_parse(t.buf, t.used, "probe", scene, err, sizeof err);
}

/* A claimed contact capability whose particle probe the method refused:
 * 1 when the body probe is created and stepped 200 x 1 ms and its bodies
 * read back finite (as the particle probes are judged: handling, not
 * stability), 0 when it is refused too with SB_ERR_UNSUPPORTED (why: the
 * engine's reason), -1 when it fails otherwise (why: how). */
static int body_probe_handled(const sb_engine *e, const sb_method *m, int dim, unsigned cap, char *why,
                              size_t why_size)
{
    sb_scene s;
    if (body_probe_scene(dim, cap, &s) != 0) {
        snprintf(why, why_size, "no body probe");
        return -1;
    }
    char err[400] = "";
    sb_instance *inst = NULL;
    sb_status st = e->create(&s, m->name, NULL, 0, &inst, err, sizeof err);
    int handled = -1;
    if (st != SB_OK || !inst) {
        handled = st == SB_ERR_UNSUPPORTED && err[0] ? 0 : -1;
        snprintf(why, why_size, "bodies: create: %s (status %d)", err[0] ? err : "no message", (int)st);
    } else {
        for (int k = 0; k < 200 && st == SB_OK; ++k)
            if ((st = e->step(inst, 1e-3, err, sizeof err)) != SB_OK)
                snprintf(why, why_size, "bodies: step %d: %s (status %d)", k + 1, err, (int)st);
        sb_body_state b[2];
        if (st == SB_OK && e->read_bodies && (st = e->read_bodies(inst, b)) != SB_OK)
            snprintf(why, why_size, "bodies: read_bodies: status %d", (int)st);
        if (st == SB_OK && !(all_finite(b[0].x, 3) && all_finite(b[1].x, 3) && all_finite(b[0].v, 3) &&
                             all_finite(b[1].v, 3)))
            snprintf(why, why_size, "bodies: non-finite state after 200 steps of 1 ms");
        else if (st == SB_OK)
            handled = 1;
        e->destroy(inst);
    }
    sb_scene_free(&s);
    return handled;
}

/* ---- descriptor and arguments -------------------------------------------- */

static void check_descriptor(const sb_engine *e, sb_conformance *c)
{
    char wrong[400] = "";
    if (!e->name || !*e->name)
        list_add(wrong, sizeof wrong, "no name");
    if (!e->version || !*e->version)
        list_add(wrong, sizeof wrong, "no version");
    if (e->precision != SB_PRECISION_FLOAT && e->precision != SB_PRECISION_DOUBLE)
        list_add(wrong, sizeof wrong, "precision neither float nor double");
    if (e->method_count == 0 && e->pair_method_count == 0 && e->mesh_method_count == 0)
        list_add(wrong, sizeof wrong, "no methods of any kind");
    for (uint32_t i = 0; i < e->method_count; ++i) {
        const sb_method *m = &e->methods[i];
        char item[200];
        if (!m->name || !*m->name || !m->description || !*m->description) {
            snprintf(item, sizeof item, "method %u without a name or description", i);
            list_add(wrong, sizeof wrong, item);
            continue;
        }
        for (uint32_t j = 0; j < i; ++j)
            if (e->methods[j].name && strcmp(e->methods[j].name, m->name) == 0) {
                snprintf(item, sizeof item, "method %s declared twice", m->name);
                list_add(wrong, sizeof wrong, item);
            }
        if (m->capabilities & ~e->capabilities) {
            snprintf(item, sizeof item, "%s claims capabilities the engine does not", m->name);
            list_add(wrong, sizeof wrong, item);
        }
        if (!(m->capabilities & (SB_CAP_DIM2 | SB_CAP_DIM3))) {
            snprintf(item, sizeof item, "%s claims neither 2-D nor 3-D", m->name);
            list_add(wrong, sizeof wrong, item);
        }
    }
    if (wrong[0])
        sb_conformance_add(c, "descriptor", "", SB_CHECK_FAIL, "%s", wrong);
    else
        sb_conformance_add(c, "descriptor", "", SB_CHECK_PASS, "%s %s, abi %u.%u, %u methods, %u pair, %u mesh",
                           e->name, e->version, e->abi_major, e->abi_minor, e->method_count, e->pair_method_count,
                           e->mesh_method_count);
}

/* One create that must be refused with `want`, a message and no instance. */
static int refused_as(const sb_engine *e, const sb_scene *s, const char *method, const sb_option *opts, size_t n,
                      sb_status want, char *why, size_t why_size)
{
    sb_instance *inst = NULL;
    char err[512] = "";
    const sb_status st = e->create(s, method, opts, n, &inst, err, sizeof err);
    if (inst && st == SB_OK)
        e->destroy(inst);
    if (st == want && err[0] && !inst)
        return 1;
    if (st == SB_OK)
        snprintf(why, why_size, "accepted");
    else
        snprintf(why, why_size, "status %d%s%s", (int)st, err[0] ? "" : " without a message",
                 inst ? " and an instance" : "");
    return 0;
}

static void check_bad_arguments(const sb_engine *e, sb_conformance *c)
{
    if (e->method_count == 0)
        return;
    const sb_method *m = &e->methods[0];
    sb_scene s;
    if (probe_scene(first_dim(m->capabilities), PROBE_BASE, &s) != 0)
        return;
    char a[300] = "", b[300] = "";
    const sb_option bogus = {"no_such_option", "1"};
    const int method_ok = refused_as(e, &s, "no_such_method", NULL, 0, SB_ERR_INVALID, a, sizeof a);
    const int option_ok = refused_as(e, &s, m->name, &bogus, 1, SB_ERR_INVALID, b, sizeof b);
    if (method_ok && option_ok)
        sb_conformance_add(c, "bad arguments", "", SB_CHECK_PASS,
                           "unknown method and unknown option (on %s) refused with SB_ERR_INVALID and a message",
                           m->name);
    else
        sb_conformance_add(c, "bad arguments", "", SB_CHECK_FAIL, "%s%s%s%s%s", method_ok ? "" : "unknown method: ",
                           method_ok ? "" : a, !method_ok && !option_ok ? "; " : "",
                           option_ok ? "" : "unknown option no_such_option=1: ", option_ok ? "" : b);
    sb_scene_free(&s);
}

/* ---- capabilities: refused when lacking, handled when claimed ------------ */

static void check_capabilities(const sb_engine *e, const sb_method *m, sb_conformance *c)
{
    char refused[400] = "", wrongly[600] = "", handled[400] = "", failed[600] = "", refused_both[1200] = "";
    int refusals = 0, accepted = 0;
    for (int dim = 2; dim <= 3; ++dim) {
        char in_dim[300] = "";
        int handled_in_dim = 0;
        for (size_t p = 0; p <= PROBE_COUNT; ++p) {
            const unsigned cap = p == PROBE_COUNT ? PROBE_BASE : kProbeCaps[p];
            if (!has_dim(m->capabilities, dim) && cap != PROBE_BASE)
                continue; /* the dimension alone is refused: the base probe shows it */
            sb_scene s;
            if (probe_scene(dim, cap, &s) != 0)
                continue;
            const uint64_t lacking = sb_scene_needs(&s) & ~m->capabilities;
            char item[600], why[500];
            snprintf(item, sizeof item, "%s %dd", probe_name(cap), dim);
            if (lacking) {
                ++refusals;
                if (refused_as(e, &s, m->name, NULL, 0, SB_ERR_UNSUPPORTED, why, sizeof why)) {
                    list_add(refused, sizeof refused, item);
                } else {
                    snprintf(item + strlen(item), sizeof item - strlen(item), ": %s", why);
                    list_add(wrongly, sizeof wrongly, item);
                }
            } else {
                ++accepted;
                double x[64], v[64];
                const sb_status st = run_probe(e, m->name, &s, 200, 1e-3, x, v, why, sizeof why);
                int on_bodies = -2; /* not tried */
                char body_why[500] = "";
                if (st == SB_ERR_UNSUPPORTED && (m->capabilities & SB_CAP_RIGID_BODIES) && cap != PROBE_BASE &&
                    ((1u << cap) & BODY_CONTACT_CAPS))
                    on_bodies = body_probe_handled(e, m, dim, cap, body_why, sizeof body_why);
                if (on_bodies == 1) {
                    char name[64];
                    snprintf(name, sizeof name, "%s (bodies)", probe_name(cap));
                    list_add(in_dim, sizeof in_dim, name);
                    ++handled_in_dim;
                } else if (on_bodies == 0) {
                    snprintf(item + strlen(item), sizeof item - strlen(item), ": particles: %s; %s", why, body_why);
                    list_add(refused_both, sizeof refused_both, item);
                } else if (st != SB_OK || !all_finite(x, dof(&s)) || !all_finite(v, dof(&s))) {
                    snprintf(item + strlen(item), sizeof item - strlen(item), ": %s%s%s",
                             st != SB_OK ? why : "non-finite state after 200 steps of 1 ms", body_why[0] ? "; " : "",
                             body_why);
                    list_add(failed, sizeof failed, item);
                } else {
                    list_add(in_dim, sizeof in_dim, probe_name(cap));
                    ++handled_in_dim;
                }
            }
            sb_scene_free(&s);
        }
        char summary[340];
        if (handled_in_dim == (int)PROBE_COUNT + 1)
            snprintf(summary, sizeof summary, "%dd: every probe", dim);
        else
            snprintf(summary, sizeof summary, "%dd: %s", dim, in_dim);
        if (handled_in_dim)
            list_add(handled, sizeof handled, summary);
    }
    if (wrongly[0])
        sb_conformance_add(c, "refuses what it lacks", m->name, SB_CHECK_FAIL,
                           "not refused with SB_ERR_UNSUPPORTED and a message: %s", wrongly);
    else if (refusals)
        sb_conformance_add(c, "refuses what it lacks", m->name, SB_CHECK_PASS, "%d refused: %s", refusals, refused);
    else
        sb_conformance_add(c, "refuses what it lacks", m->name, SB_CHECK_PASS, "claims every probe's needs");
    if (refused_both[0]) /* a limit the caps cannot say (one claim for every content and dimension): stated */
        sb_conformance_add(c, "claimed but refused", m->name, SB_CHECK_NOTE,
                           "refused with SB_ERR_UNSUPPORTED and a reason for particles and for bodies: %s",
                           refused_both);
    if (failed[0])
        sb_conformance_add(c, "handles what it claims", m->name, SB_CHECK_FAIL, "%s", failed);
    else
        sb_conformance_add(c, "handles what it claims", m->name, SB_CHECK_PASS,
                           "%d probes created and stepped 200 x 1 ms: %s", accepted, handled);
}

/* ---- order on the shipped closed forms ------------------------------------ */

static const char *const kClosedForms[] = {"projectile", "spring_oscillator", "damped_oscillator", "drag_decay"};

/* Runs the order sweeps of one method; *smallest gets the smallest error
 * any of them reached, relative to its scene's size. */
static void check_order(const sb_engine *e, const sb_method *m, const sb_conformance_options *o, sb_conformance *c,
                        double *smallest)
{
    int ran = 0;
    for (size_t k = 0; k < sizeof kClosedForms / sizeof kClosedForms[0]; ++k)
        for (int dim = 3; dim >= 2; --dim) {
            char path[1200], err[512], check[48];
            snprintf(path, sizeof path, "%s/%s%s.json", o->scenes_dir, kClosedForms[k], dim == 2 ? "_2d" : "");
            sb_scene s;
            if (sb_scene_load(path, &s, err, sizeof err) != 0)
                continue; /* scenes directory without it */
            snprintf(check, sizeof check, "order: %s", s.name);
            if (sb_scene_needs(&s) & ~m->capabilities) {
                sb_scene_free(&s);
                continue;
            }
            ++ran;
            sb_sweep w;
            if (sb_convergence_sweep_until_fitted(e, m->name, &s, 50, o->levels, 5, &w, err, sizeof err) != 0) {
                sb_conformance_add(c, check, m->name, SB_CHECK_FAIL, "%s", err);
                sb_scene_free(&s);
                continue;
            }
            for (size_t i = 0; i < w.count; ++i)
                if (isfinite(w.max_pos[i]) && w.scene_size > 0 && w.max_pos[i] / w.scene_size < *smallest)
                    *smallest = w.max_pos[i] / w.scene_size;
            size_t first = 0, last = w.count - 1;
            while (first < last && !isfinite(w.max_pos[first]))
                ++first; /* the largest steps may diverge */
            if (w.fit.exact) {
                sb_conformance_add(c, check, m->name, SB_CHECK_PASS,
                                   "exact: every error at round-off (declared %d)", m->order);
            } else if ((!w.fit.ok || w.fit.order < 0.5) && w.max_pos[last] <= 1e-6 * w.scene_size) {
                /* it reaches the closed form; error control or round-off hides the order */
                sb_conformance_add(c, check, m->name, SB_CHECK_NOTE,
                                   "no order measurable: error already %.3g m (%.2g of the scene size) at dt %.3g s "
                                   "and %.3g m at dt %.3g s (declared %d)",
                                   w.max_pos[first], w.max_pos[first] / w.scene_size, w.dt[first], w.max_pos[last],
                                   w.dt[last], m->order);
            } else if (!w.fit.ok || w.fit.order < 0.5) {
                sb_conformance_add(c, check, m->name, SB_CHECK_FAIL,
                                   "does not converge to the closed form: error %.3g m at dt %.3g s, %.3g m at "
                                   "dt %.3g s (declared order %d); is something the scene holds left out?",
                                   w.max_pos[first], w.dt[first], w.max_pos[last], w.dt[last], m->order);
            } else if (m->order == 0) {
                sb_conformance_add(c, check, m->name, SB_CHECK_NOTE, "order %.2f, none declared", w.fit.order);
            } else if (fabs(w.fit.order - m->order) <= 0.3) {
                sb_conformance_add(c, check, m->name, SB_CHECK_PASS, "order %.2f (declared %d), dt %.3g..%.3g s",
                                   w.fit.order, m->order, w.dt[w.fit.first], w.dt[w.fit.first + w.fit.count - 1]);
            } else {
                sb_conformance_add(c, check, m->name, SB_CHECK_FAIL,
                                   "order %.2f, declared %d (fitted on dt %.3g..%.3g s)", w.fit.order, m->order,
                                   w.dt[w.fit.first], w.dt[w.fit.first + w.fit.count - 1]);
            }
            sb_scene_free(&s);
        }
    if (!ran)
        sb_conformance_add(c, "order", m->name, SB_CHECK_SKIP, "no shipped closed-form scene it can express in %s",
                           o->scenes_dir);
}

/* ---- precision: the initial state read back ------------------------------- */

static void check_precision(const sb_engine *e, double smallest, sb_conformance *c)
{
    const sb_method *m = NULL;
    for (uint32_t i = 0; i < e->method_count && !m; ++i)
        m = &e->methods[i];
    if (!m)
        return;
    sb_scene s;
    if (probe_scene(first_dim(m->capabilities), PROBE_BASE, &s) != 0)
        return;
    double x[6], v[6], worst = 0;
    char err[512];
    if (run_probe(e, m->name, &s, 0, 1e-3, x, v, err, sizeof err) != SB_OK) {
        sb_conformance_add(c, "precision", m->name, SB_CHECK_FAIL, "%s", err);
        sb_scene_free(&s);
        return;
    }
    for (size_t i = 0; i < dof(&s); ++i) {
        const double x0 = s.particles[i / (size_t)s.dim].x[i % (size_t)s.dim];
        const double v0 = s.particles[i / (size_t)s.dim].v[i % (size_t)s.dim];
        if (x0 != 0)
            worst = fmax(worst, fabs(x[i] - x0) / fabs(x0));
        if (v0 != 0)
            worst = fmax(worst, fabs(v[i] - v0) / fabs(v0));
    }
    sb_scene_free(&s);
    /* Rounding to float changes 0.1 by 1.5e-8 of itself; a double keeps it. */
    const double float_half_ulp = 0x1p-24, double_ulp = 0x1p-52;
    char floor_text[96] = "";
    if (smallest < INFINITY)
        snprintf(floor_text, sizeof floor_text, "; smallest error of its sweeps %.2g of the scene size", smallest);
    if (e->precision == SB_PRECISION_DOUBLE) {
        sb_conformance_add(c, "precision", m->name, worst <= double_ulp ? SB_CHECK_PASS : SB_CHECK_FAIL,
                           "declared double; initial state read back with a relative change of %.2g (%s)%s", worst,
                           worst <= double_ulp ? "within a double's rounding" : "more than a double's rounding",
                           floor_text);
    } else {
        const int rounded = worst > 1e-12 && worst <= 2 * float_half_ulp;
        const int floor_ok = !(smallest < 1e-10);
        sb_conformance_add(c, "precision", m->name, rounded && floor_ok ? SB_CHECK_PASS : SB_CHECK_FAIL,
                           "declared float; initial state read back with a relative change of %.2g (%s)%s%s", worst,
                           rounded ? "a float's rounding" : worst <= 1e-12 ? "kept as doubles" : "more than a float's",
                           floor_text, floor_ok ? "" : ", below what float can reach");
    }
}

/* ---- read_state -------------------------------------------------------- */

static void check_read_state(const sb_engine *e, const sb_method *m, sb_conformance *c)
{
    char wrong[500] = "", sizes[64] = "";
    for (int dim = 2; dim <= 3; ++dim) {
        if (!has_dim(m->capabilities, dim))
            continue;
        sb_scene s;
        if (probe_scene(dim, PROBE_BASE, &s) != 0)
            continue;
        const size_t n = dof(&s), pad = 8;
        const double sentinel = -123456.789;
        double x[16], v[16], x2[16], v2[16];
        for (size_t i = 0; i < n + pad; ++i)
            x[i] = v[i] = x2[i] = v2[i] = sentinel;
        sb_instance *inst = NULL;
        char err[512] = "", item[200];
        if (e->create(&s, m->name, NULL, 0, &inst, err, sizeof err) != SB_OK || !inst) {
            snprintf(item, sizeof item, "%dd: create: %s", dim, err);
            list_add(wrong, sizeof wrong, item);
            sb_scene_free(&s);
            continue;
        }
        for (int k = 0; k < 10; ++k)
            e->step(inst, 1e-3, err, sizeof err);
        const sb_status both = e->read_state(inst, x, v);
        const sb_status only_x = e->read_state(inst, x2, NULL), only_v = e->read_state(inst, NULL, v2);
        e->destroy(inst);
        int short_write = 0, overrun = 0;
        for (size_t i = 0; i < n; ++i)
            short_write |= x[i] == sentinel || v[i] == sentinel;
        for (size_t i = n; i < n + pad; ++i)
            overrun |= x[i] != sentinel || v[i] != sentinel || x2[i] != sentinel || v2[i] != sentinel;
        const int same = memcmp(x, x2, n * sizeof *x) == 0 && memcmp(v, v2, n * sizeof *v) == 0;
        if (both || only_x || only_v || short_write || overrun || !same) {
            snprintf(item, sizeof item, "%dd (%zu particles x %d): %s%s%s%s", dim, s.particle_count, dim,
                     both || only_x || only_v ? "a NULL array or both refused; " : "",
                     short_write ? "fewer numbers written than particles x dim; " : "",
                     overrun ? "written past particles x dim; " : "",
                     !same ? "one array alone differs from both at once" : "");
            list_add(wrong, sizeof wrong, item);
        }
        char sz[32];
        snprintf(sz, sizeof sz, "%zu", n);
        list_add(sizes, sizeof sizes, sz);
        sb_scene_free(&s);
    }
    if (wrong[0])
        sb_conformance_add(c, "read_state", m->name, SB_CHECK_FAIL, "%s", wrong);
    else
        sb_conformance_add(c, "read_state", m->name, SB_CHECK_PASS,
                           "%s numbers per array, nothing past them, either array alone", sizes);
}

/* ---- read_bodies (ABI 1.3) ------------------------------------------------ */

/* Two free bodies spinning under gravity, the second with its principal
 * axes turned in its body frame: read back at the start they must be the
 * scene's state (orientation of the scene's body frame, world-frame omega),
 * and after 100 steps of 1e-3 s keep a unit quaternion and, torque-free,
 * their rotational energy and |L| to 1e-3 (any first-order method keeps
 * them to ~h |omega|^2 over 0.1 s), with nothing written past the bodies. */
static const char kBodyProbe[] =
    "{\"name\": \"probe_rigid_bodies\", \"duration\": 1, \"samples\": 0, \"bodies\": ["
    "{\"mass\": 2, \"inertia\": [1, 2, 3], \"x\": [0.1, 1, 0.2], \"v\": [0.3, 0, 0.1], \"omega\": [0.2, 1.5, 0.3]},"
    "{\"mass\": 1, \"inertia\": {\"principal\": [0.5, 0.7, 1.1], \"frame\": [0.9238795325112867, 0, 0.3826834323650898, 0]},"
    " \"x\": [-0.4, 1.5, 0.6], \"q\": [0.8660254037844387, 0.5, 0, 0], \"omega\": [-1, 0.4, 0.8]}]}";
/* The same for a method without dim3 (the 2-D engines): two bodies turning about z. */
static const char kBodyProbe2d[] =
    "{\"name\": \"probe_rigid_bodies_2d\", \"dim\": 2, \"duration\": 1, \"samples\": 0, \"bodies\": ["
    "{\"mass\": 2, \"inertia\": 3, \"x\": [0.1, 1], \"v\": [0.3, 0.1], \"angle\": 0.4, \"omega\": 1.5},"
    "{\"mass\": 1, \"inertia\": 1.1, \"x\": [-0.4, 1.5], \"angle\": -2.5, \"omega\": -1}]}";

/* A reported state's rotational energy and world angular momentum. */
static double rotational_energy(const sb_body *b, const sb_body_state *st, double L[3])
{
    const sb_rigid_body r = sb_rigid_from_body_state(b, st);
    sb_rigid_angular_momentum_world(&r, L);
    return sb_rigid_rotational_energy(&r);
}

static void check_read_bodies(const sb_engine *e, const sb_method *m, sb_conformance *c)
{
    if (!(m->capabilities & SB_CAP_RIGID_BODIES))
        return;
    if (!e->read_bodies) {
        sb_conformance_add(c, "read_bodies", m->name, SB_CHECK_FAIL, "claims rigid_bodies but has no read_bodies");
        return;
    }
    sb_scene s;
    char err[512] = "";
    const int planar = !has_dim(m->capabilities, 3);
    if (sb_scene_parse(planar ? kBodyProbe2d : kBodyProbe, planar ? sizeof kBodyProbe2d - 1 : sizeof kBodyProbe - 1,
                       "probe", &s, err, sizeof err) != 0) {
        sb_conformance_add(c, "read_bodies", m->name, SB_CHECK_FAIL, "probe scene: %s", err);
        return;
    }
    enum { PAD = 2 };
    sb_body_state start[2 + PAD], end[2 + PAD];
    memset(start, 0x5a, sizeof start);
    memset(end, 0x5a, sizeof end);
    const sb_body_state sentinel = start[2];
    sb_instance *inst = NULL;
    char wrong[500] = "", item[200];
    if (e->create(&s, m->name, NULL, 0, &inst, err, sizeof err) != SB_OK || !inst) {
        sb_conformance_add(c, "read_bodies", m->name, SB_CHECK_FAIL, "create: %s", err);
        sb_scene_free(&s);
        return;
    }
    const sb_status first = e->read_bodies(inst, start);
    for (int k = 0; k < 100; ++k)
        e->step(inst, 1e-3, err, sizeof err);
    const sb_status last = e->read_bodies(inst, end);
    e->destroy(inst);
    const double tolerance = e->precision == SB_PRECISION_FLOAT ? 1e-6 : 1e-12;
    double worst_start = 0.0, worst_drift = 0.0, worst_norm = 0.0;
    for (size_t i = 0; i < 2; ++i) {
        const sb_body *b = &s.bodies[i];
        const double sign = start[i].q[0] * b->q[0] + start[i].q[1] * b->q[1] + start[i].q[2] * b->q[2] +
                                    start[i].q[3] * b->q[3] < 0 ? -1.0 : 1.0;
        for (int d = 0; d < 3; ++d) {
            worst_start = fmax(worst_start, fabs(start[i].x[d] - b->x[d]));
            worst_start = fmax(worst_start, fabs(start[i].v[d] - b->v[d]));
            worst_start = fmax(worst_start, fabs(start[i].omega[d] - b->omega[d]));
        }
        for (int d = 0; d < 4; ++d)
            worst_start = fmax(worst_start, fabs(sign * start[i].q[d] - b->q[d]));
        double L0[3], L1[3];
        const double e0 = rotational_energy(b, &start[i], L0), e1 = rotational_energy(b, &end[i], L1);
        const double m0 = sqrt(L0[0] * L0[0] + L0[1] * L0[1] + L0[2] * L0[2]);
        const double m1 = sqrt(L1[0] * L1[0] + L1[1] * L1[1] + L1[2] * L1[2]);
        worst_drift = fmax(worst_drift, fmax(fabs(e1 / e0 - 1.0), fabs(m1 / m0 - 1.0)));
        const double n = sqrt(end[i].q[0] * end[i].q[0] + end[i].q[1] * end[i].q[1] + end[i].q[2] * end[i].q[2] +
                              end[i].q[3] * end[i].q[3]);
        worst_norm = fmax(worst_norm, fabs(n - 1.0));
    }
    const int overrun = memcmp(&start[2], &sentinel, sizeof sentinel) != 0 || memcmp(&end[2], &sentinel, sizeof sentinel) != 0;
    if (first != SB_OK || last != SB_OK)
        list_add(wrong, sizeof wrong, "read_bodies refused");
    if (!(worst_start <= tolerance)) {
        snprintf(item, sizeof item, "the start read back %.3g from the scene's (frames: q of the body frame, world omega)",
                 worst_start);
        list_add(wrong, sizeof wrong, item);
    }
    if (!(worst_drift <= 1e-3)) {
        snprintf(item, sizeof item, "a torque-free body's E or |L| changed by %.3g in 0.1 s", worst_drift);
        list_add(wrong, sizeof wrong, item);
    }
    if (!(worst_norm <= 100 * tolerance)) {
        snprintf(item, sizeof item, "|q| is %.3g from 1", worst_norm);
        list_add(wrong, sizeof wrong, item);
    }
    if (overrun)
        list_add(wrong, sizeof wrong, "written past the scene's bodies");
    if (wrong[0])
        sb_conformance_add(c, "read_bodies", m->name, SB_CHECK_FAIL, "%s", wrong);
    else
        sb_conformance_add(c, "read_bodies", m->name, SB_CHECK_PASS,
                           "2 bodies: the start to %.1g, E and |L| kept to %.1g over 100 steps, |q| 1 to %.1g",
                           worst_start, worst_drift, worst_norm);
    sb_scene_free(&s);
}

/* ---- repeat: bit-identical runs ------------------------------------------ */

static void check_repeat(const sb_engine *e, const sb_method *m, sb_conformance *c)
{
    const int dim = first_dim(m->capabilities);
    sb_scene s;
    const unsigned cap = m->capabilities & SB_CAP_SPRINGS ? 2 : PROBE_BASE;
    if (probe_scene(dim, cap, &s) != 0)
        return;
    enum { STEPS = 300 };
    const size_t n = dof(&s);
    double a[32], b[32], ci[32], di[32];
    char err[512];
    sb_status st = run_probe(e, m->name, &s, STEPS, 1e-3, a, a + n, err, sizeof err);
    if (st == SB_OK)
        st = run_probe(e, m->name, &s, STEPS, 1e-3, b, b + n, err, sizeof err);
    sb_instance *one = NULL, *two = NULL;
    if (st == SB_OK && (st = e->create(&s, m->name, NULL, 0, &one, err, sizeof err)) == SB_OK &&
        (st = e->create(&s, m->name, NULL, 0, &two, err, sizeof err)) == SB_OK) {
        for (int k = 0; k < STEPS && st == SB_OK; ++k)
            if ((st = e->step(one, 1e-3, err, sizeof err)) == SB_OK)
                st = e->step(two, 1e-3, err, sizeof err);
        if (st == SB_OK)
            st = e->read_state(one, ci, ci + n);
        if (st == SB_OK)
            st = e->read_state(two, di, di + n);
    }
    if (one)
        e->destroy(one);
    if (two)
        e->destroy(two);
    if (st != SB_OK) {
        sb_conformance_add(c, "repeat", m->name, SB_CHECK_FAIL, "probe %s %dd: %s", probe_name(cap), dim, err);
    } else {
        double worst = 0;
        for (size_t i = 0; i < 2 * n; ++i)
            worst = fmax(worst, fmax(fabs(b[i] - a[i]), fmax(fabs(ci[i] - a[i]), fabs(di[i] - a[i]))));
        const int same = memcmp(a, b, 2 * n * sizeof *a) == 0 && memcmp(a, ci, 2 * n * sizeof *a) == 0 &&
                         memcmp(a, di, 2 * n * sizeof *a) == 0;
        sb_conformance_add(c, "repeat", m->name, same ? SB_CHECK_PASS : SB_CHECK_NOTE,
                           same ? "bit-identical: two runs, and two instances stepped in turn (%d steps, probe %s %dd)"
                                : "NOT bit-identical after %d steps (probe %s %dd): largest difference %.3g",
                           STEPS, probe_name(cap), dim, worst);
    }
    sb_scene_free(&s);
}

/* ---- pair methods against brute force ------------------------------------ */

/* n spheres of the shipped sphere_cloud generator (the pairs kind's
 * clouds), radii spread by half either way, into *centers (dim a sphere)
 * and *radii, which the caller frees. 0, or -1 when it cannot be made. */
static int sphere_cloud(int dim, size_t n, double **centers, double **radii)
{
    char text[256], err[512];
    snprintf(text, sizeof text,
             "{\"name\": \"cloud\", \"dim\": %d, \"duration\": 1, \"generator\": \"sphere_cloud\", "
             "\"params\": {\"n\": %zu, \"radius_spread\": 0.5}}",
             dim, n);
    sb_scene s;
    if (sb_scene_parse(text, strlen(text), "cloud", &s, err, sizeof err) != 0)
        return -1;
    *centers = calloc((size_t)dim * n + 1, sizeof(double));
    *radii = calloc(n + 1, sizeof(double));
    for (size_t i = 0; *centers && *radii && i < n; ++i) {
        for (int d = 0; d < dim; ++d)
            (*centers)[(size_t)dim * i + d] = s.particles[i].x[d];
        (*radii)[i] = s.particles[i].radius;
    }
    sb_scene_free(&s);
    return *centers && *radii ? 0 : -1;
}

static int compare_pairs(const void *a, const void *b)
{
    const uint32_t *p = a, *q = b;
    return p[0] != q[0] ? (p[0] < q[0] ? -1 : 1) : p[1] != q[1] ? (p[1] < q[1] ? -1 : 1) : 0;
}

/* One cloud: the method's pairs against brute force. 0, or a reason. */
static int pairs_match(const sb_engine *e, const sb_method *pm, int dim, size_t n, const double *centers,
                       const double *radii, size_t *found, char *why, size_t why_size)
{
    sb_pair_output out = sb_host_pair_output(); /* capacity 0: the plugin must grow() it */
    char err[512] = "";
    const sb_status st = e->pairs(pm->name, n, dim, centers, radii, &out, err, sizeof err);
    if (st != SB_OK) {
        snprintf(why, why_size, "status %d: %s", (int)st, err);
        free(out.pairs);
        return 1;
    }
    sb_pair_list brute = {0};
    sb_brute_force_pairs(dim, n, centers, radii, &brute, NULL);
    sb_pair_list_sort(&brute);
    int bad = 0;
    for (size_t k = 0; k < out.count && !bad; ++k)
        if (out.pairs[2 * k] >= out.pairs[2 * k + 1] || out.pairs[2 * k + 1] >= n) {
            snprintf(why, why_size, "pair (%u, %u): not i < j < n", out.pairs[2 * k], out.pairs[2 * k + 1]);
            bad = 1;
        }
    if (!bad && out.count)
        qsort(out.pairs, out.count, 2 * sizeof(uint32_t), compare_pairs);
    for (size_t k = 1; k < out.count && !bad; ++k)
        if (compare_pairs(out.pairs + 2 * k - 2, out.pairs + 2 * k) == 0) {
            snprintf(why, why_size, "pair (%u, %u) reported twice", out.pairs[2 * k], out.pairs[2 * k + 1]);
            bad = 1;
        }
    if (!bad && (out.count != brute.count ||
                 (out.count && memcmp(out.pairs, brute.pairs, 2 * out.count * sizeof(uint32_t)) != 0))) {
        size_t missing = 0, extra = 0, i = 0, j = 0;
        while (i < out.count || j < brute.count) {
            const int cmp = i == out.count ? 1 : j == brute.count ? -1 : compare_pairs(out.pairs + 2 * i, brute.pairs + 2 * j);
            if (cmp == 0)
                ++i, ++j;
            else if (cmp < 0)
                ++extra, ++i;
            else
                ++missing, ++j;
        }
        snprintf(why, why_size, "%zu pairs, brute force %zu: %zu missing, %zu not overlapping", out.count, brute.count,
                 missing, extra);
        bad = 1;
    }
    *found += out.count;
    free(out.pairs);
    sb_pair_list_free(&brute);
    return bad;
}

static void check_pairs(const sb_engine *e, sb_conformance *c)
{
    for (uint32_t p = 0; e->pairs && p < e->pair_method_count; ++p) {
        const sb_method *pm = &e->pair_methods[p];
        char wrong[500] = "", item[400], why[300];
        size_t found = 0, clouds = 0;
        for (int dim = 2; dim <= 3; ++dim) {
            if ((pm->capabilities & (SB_CAP_DIM2 | SB_CAP_DIM3)) && !has_dim(pm->capabilities, dim))
                continue;
            /* a random cloud, everything at one point, one sphere, none */
            static const size_t sizes[] = {500, 30, 1, 0};
            for (size_t k = 0; k < sizeof sizes / sizeof sizes[0]; ++k) {
                const size_t n = sizes[k];
                double *centers = NULL, *radii = NULL;
                if (k == 1) { /* coincident: every pair overlaps */
                    centers = calloc(3 * n, sizeof(double)), radii = calloc(n, sizeof(double));
                    for (size_t i = 0; centers && radii && i < n; ++i) {
                        for (int d = 0; d < dim; ++d)
                            centers[(size_t)dim * i + d] = 0.5;
                        radii[i] = 0.1;
                    }
                } else if (n > 0 && sphere_cloud(dim, n, &centers, &radii) != 0) {
                    snprintf(item, sizeof item, "n = %zu %dd: the sphere_cloud generator failed", n, dim);
                    list_add(wrong, sizeof wrong, item);
                }
                if ((n == 0 || (centers && radii)) && pairs_match(e, pm, dim, n, centers, radii, &found, why, sizeof why)) {
                    snprintf(item, sizeof item, "n = %zu %dd: %s", n, dim, why);
                    list_add(wrong, sizeof wrong, item);
                }
                ++clouds;
                free(centers);
                free(radii);
            }
        }
        if (wrong[0])
            sb_conformance_add(c, "pairs", pm->name, SB_CHECK_FAIL, "%s", wrong);
        else
            sb_conformance_add(c, "pairs", pm->name, SB_CHECK_PASS,
                               "%zu clouds (random, coincident, one, none): %zu pairs, equal to brute force", clouds,
                               found);
    }
    if (e->mesh_method_count)
        sb_conformance_add(c, "mesh pairs", "", SB_CHECK_SKIP,
                           "%u mesh methods: not checked here (stepbench mesh-query runs them)", e->mesh_method_count);
}

/* ---- all of them ----------------------------------------------------------- */

void sb_conformance_run(const sb_engine *e, const sb_conformance_options *o, sb_conformance *c)
{
    check_descriptor(e, c);
    check_bad_arguments(e, c);
    double smallest = INFINITY;
    for (uint32_t i = 0; i < e->method_count; ++i) {
        const sb_method *m = &e->methods[i];
        if (o->method && strcmp(o->method, m->name) != 0)
            continue;
        if (sb_method_steps_particles(m)) {
            check_capabilities(e, m, c);
            check_order(e, m, o, c, &smallest);
            check_read_state(e, m, c);
            check_repeat(e, m, c);
        } else {
            sb_conformance_add(c, "particles", m->name, SB_CHECK_SKIP,
                               "steps rigid bodies only: the particle checks do not apply");
        }
        check_read_bodies(e, m, c);
    }
    check_precision(e, smallest, c);
    check_pairs(e, c);
}

void sb_conformance_lifecycle(const sb_engine *e)
{
    for (uint32_t i = 0; i < e->method_count; ++i) {
        sb_scene s;
        const sb_method *m = &e->methods[i];
        if (!sb_method_steps_particles(m) ||
            probe_scene(first_dim(m->capabilities), m->capabilities & SB_CAP_SPRINGS ? 2 : PROBE_BASE, &s) != 0)
            continue;
        double state[16];
        char err[512];
        for (int round = 0; round < 2; ++round)
            run_probe(e, m->name, &s, 20, 1e-3, state, state + 8, err, sizeof err);
        sb_scene_free(&s);
    }
    for (uint32_t p = 0; e->pairs && p < e->pair_method_count; ++p) {
        const sb_method *pm = &e->pair_methods[p];
        const int dim = (pm->capabilities & SB_CAP_DIM3) || !(pm->capabilities & SB_CAP_DIM2) ? 3 : 2;
        double *centers = NULL, *radii = NULL;
        size_t found = 0;
        char why[300];
        if (sphere_cloud(dim, 100, &centers, &radii) == 0)
            pairs_match(e, pm, dim, 100, centers, radii, &found, why, sizeof why);
        free(centers);
        free(radii);
    }
}
