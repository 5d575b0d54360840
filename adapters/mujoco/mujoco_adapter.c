/* MuJoCo 2.2 (double) as a stepbench engine.
 *
 * MuJoCo 2.2 builds models only from MJCF, so the adapter writes the scene
 * as MJCF text and loads it from memory through MuJoCo's virtual file
 * system. Mapping of a scene:
 *   - each free particle is a body at the particle's initial position with
 *     one slide joint per dimension (x, y and, in 3-D, z) and an inertial
 *     of the particle's mass at its origin; its position is that origin plus
 *     the joints' qpos. Pinned particles are sites on the world body;
 *   - gravity is the model's option; m->opt.timestep = h, one mj_step per
 *     call, with the method's integrator: mjINT_EULER (semi-implicit: qvel
 *     first, then qpos with the new qvel), mjINT_RK4, or mjINT_IMPLICIT
 *     (in 2.2, only damping forces are taken implicitly);
 *   - methods `euler`, `rk4`, `implicit`: each spring a spatial tendon
 *     between the two particles' sites with stiffness k, springlength
 *     (the rest length) and damping c — MuJoCo's own passive tendon force
 *     -(k (L - rest) + c dL/dt) along the tendon, the scene's spring exactly;
 *     drag is each slide joint's damping c (-c v per component);
 *   - methods `euler_forces`, `rk4_forces`, `implicit_forces`: the scene's
 *     spring and drag forces computed by the adapter (as the core computes
 *     them) in MuJoCo's passive-force callback, mjcb_passive, which MuJoCo
 *     calls at every evaluation of the dynamics — each RK4 stage included.
 *     Forces set once per step (qfrc_applied) would hold RK4 to first order.
 *     The callback is one global of the library: the adapter finds the
 *     instance by its model, so any number of instances may live at once;
 *   - contacts of particles: MuJoCo's contacts are soft (solref, solimp)
 *     and have no coefficient of restitution; particle scenes with colliders
 *     or sphere contacts are skipped with that reason;
 *   - rigid bodies and hinge/ball joints (methods `euler`, `rk4`,
 *     `implicit`): an MJCF kinematic tree in reduced coordinates, written and
 *     read back by mujoco_bodies.c (its opening comment has the mapping),
 *     with the bodies' shapes colliding with the scene's colliders and, with
 *     contact.pairs, with each other (the contact mapping is there too:
 *     soft contacts, the restitution as the contact spring's damping ratio,
 *     options cone, impedance, timeconst); bodies take no particles,
 *     springs or drag beside them.
 * MuJoCo's errors call mju_user_error, whose default exits the process: the
 * adapter's handler jumps back to the entry point, which returns the
 * message. Warnings (its default prints them on stdout, where the
 * harness's JSON goes) are kept silent; a bad qacc, qvel or qpos makes
 * MuJoCo reset the state to the model's initial one and carry on, so the
 * adapter watches those warnings and reports the run's state as NaN from
 * there: the harness records it as diverged, not as a fresh start.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <mujoco/mujoco.h>
#include <setjmp.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "adapter_common.h"
#include "mujoco_bodies.h"

#define MUJOCO_CAPS \
    (SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_SPRINGS | SB_CAP_SPRING_DAMPING | SB_CAP_DRAG | SB_CAP_PINNED)
#define MUJOCO_RIGID_CAPS                                                                                         \
    (SB_CAP_RIGID_BODIES | SB_CAP_HINGE_JOINTS | SB_CAP_BALL_JOINTS | SB_CAP_PLANE | SB_CAP_SPHERE_CONTACTS |        \
     SB_CAP_FRICTION | SB_CAP_RESTITUTION)
/* what every rigid method's contacts are (mujoco_bodies.c derives them) */
#define MUJOCO_CONTACTS                                                                                      \
    "; contacts soft: solref (-1/T^2, -2 zeta/T), T = timeconst 0.02 s (T >= 2 h as refsafe), zeta from e (1 "   \
    "for e <= 0.135, 0 for e = 1), solimp d = impedance 0.9999 (MuJoCo's 0.9-0.95), condim 3 (1 if mu = 0), "    \
    "friction (mu, 0, 0), margin 0, gap 0, cone pyramidal (option cone=elliptic), Newton 100 iterations, "       \
    "tolerance 1e-8, noslip 0; options cone, impedance, timeconst"

static const sb_method mujoco_methods[] = {
    {"euler",
     "mjINT_EULER (semi-implicit Euler); springs as spatial tendons, drag as joint damping; bodies in reduced "
     "coordinates, gyroscopic term explicit (bias force), exp-map quaternion; no speed cap or sleeping in 2.2" MUJOCO_CONTACTS,
     1, MUJOCO_CAPS | MUJOCO_RIGID_CAPS},
    {"rk4",
     "mjINT_RK4 (classical Runge-Kutta); springs as spatial tendons, drag as joint damping; bodies in reduced "
     "coordinates, gyroscopic term in every stage; no speed cap or sleeping in 2.2" MUJOCO_CONTACTS,
     4, MUJOCO_CAPS | MUJOCO_RIGID_CAPS},
    {"implicit",
     "mjINT_IMPLICIT (damping and the bias force's velocity derivative implicit in 2.2); springs as spatial tendons, "
     "drag as joint damping; bodies in reduced coordinates, gyroscopic term linearised; no speed cap or sleeping in 2.2"
     MUJOCO_CONTACTS,
     1, MUJOCO_CAPS | MUJOCO_RIGID_CAPS},
    {"euler_forces", "mjINT_EULER; springs and drag as forces in mjcb_passive", 1, MUJOCO_CAPS},
    {"rk4_forces", "mjINT_RK4; springs and drag as forces in mjcb_passive (every stage)", 4, MUJOCO_CAPS},
    {"implicit_forces", "mjINT_IMPLICIT; springs and drag as forces in mjcb_passive (explicit in it)", 1,
     MUJOCO_CAPS},
};
#define METHOD_COUNT (sizeof mujoco_methods / sizeof mujoco_methods[0])

struct sb_instance {
    const sb_scene *scene; /* borrowed: the host keeps it alive */
    mjModel *model;
    mjData *data;
    int forces;            /* the adapter's forces in mjcb_passive */
    int *qadr;             /* per particle: its first qpos (= qvel) index, -1 when pinned */
    int diverged;
    double *x, *v, *f;     /* dof-long scratch for the forces */
    mujoco_tree tree;      /* a scene of rigid bodies: its tree (tree.count bodies) */
    int contacts;          /* bodies with geoms: the contact spring follows the step (step_solref) */
    mujoco_contact_settings contact;
    double solref_h;       /* the step the geoms' solref was made for, 0: none yet */
};

/* ---- MuJoCo's errors and warnings ----------------------------------------- */

static jmp_buf *error_jump; /* set around every call into MuJoCo that may fail */
static char error_text[512];

static void on_error(const char *message)
{
    snprintf(error_text, sizeof error_text, "MuJoCo: %s", message);
    if (error_jump)
        longjmp(*error_jump, 1);
    abort(); /* not reached: every call into MuJoCo is guarded */
}

static void on_warning(const char *message) { (void)message; /* counted in d->warning */ }

static void install_handlers(void)
{
    mju_user_error = on_error;
    mju_user_warning = on_warning;
}

/* ---- the passive-force callback ------------------------------------------- */

#define MAX_LIVE 64
static struct { const mjModel *model; sb_instance *inst; } live[MAX_LIVE];

static void passive_forces(const mjModel *m, mjData *d)
{
    sb_instance *inst = NULL;
    for (size_t k = 0; k < MAX_LIVE && !inst; ++k)
        if (live[k].model == m)
            inst = live[k].inst;
    if (!inst)
        return; /* a tendon model: MuJoCo's own passive forces only */
    const sb_scene *s = inst->scene;
    const size_t dim = (size_t)s->dim;
    for (size_t i = 0; i < s->particle_count; ++i) {
        for (size_t c = 0; c < dim; ++c) {
            const int q = inst->qadr[i];
            inst->x[i * dim + c] = s->particles[i].x[c] + (q >= 0 ? d->qpos[q + (int)c] : 0.0);
            inst->v[i * dim + c] = q >= 0 ? d->qvel[q + (int)c] : 0.0;
        }
    }
    sb_adapter_scene_forces(s, inst->x, inst->v, inst->f);
    for (size_t i = 0; i < s->particle_count; ++i)
        if (inst->qadr[i] >= 0)
            for (size_t c = 0; c < dim; ++c)
                d->qfrc_passive[inst->qadr[i] + (int)c] += inst->f[i * dim + c];
}

static int register_live(sb_instance *inst)
{
    for (size_t k = 0; k < MAX_LIVE; ++k) {
        if (!live[k].model) {
            live[k].model = inst->model;
            live[k].inst = inst;
            mjcb_passive = passive_forces;
            return 0;
        }
    }
    return -1;
}

static void unregister_live(const sb_instance *inst)
{
    for (size_t k = 0; k < MAX_LIVE; ++k)
        if (live[k].inst == inst)
            live[k].model = NULL, live[k].inst = NULL;
}

/* ---- the scene as MJCF ----------------------------------------------------- */

/* The scene as MJCF; %.17g keeps every double exact. */
static char *scene_mjcf(const sb_scene *s, int tendons)
{
    mujoco_text t = {malloc(4096), 0, 4096, 0};
    if (!t.s)
        return NULL;
    static const char axes[3][8] = {"1 0 0", "0 1 0", "0 0 1"};
    mujoco_put(&t, "<mujoco model=\"stepbench\">\n  <option gravity=\"%.17g %.17g %.17g\"/>\n  <worldbody>\n",
        s->gravity[0], s->gravity[1], s->dim == 3 ? s->gravity[2] : 0.0);
    for (size_t i = 0; i < s->particle_count; ++i) {
        const sb_particle *p = &s->particles[i];
        const double z = s->dim == 3 ? p->x[2] : 0.0;
        if (p->fixed) {
            mujoco_put(&t, "    <site name=\"p%zu\" pos=\"%.17g %.17g %.17g\"/>\n", i, p->x[0], p->x[1], z);
            continue;
        }
        mujoco_put(&t, "    <body name=\"b%zu\" pos=\"%.17g %.17g %.17g\">\n", i, p->x[0], p->x[1], z);
        for (int c = 0; c < s->dim; ++c)
            mujoco_put(&t, "      <joint name=\"j%zu_%d\" type=\"slide\" axis=\"%s\" damping=\"%.17g\"/>\n", i, c, axes[c],
                tendons ? s->drag : 0.0);
        /* the rotational inertia never matters: slide joints only */
        mujoco_put(&t, "      <inertial pos=\"0 0 0\" mass=\"%.17g\" diaginertia=\"1 1 1\"/>\n", p->mass);
        mujoco_put(&t, "      <site name=\"p%zu\" pos=\"0 0 0\"/>\n    </body>\n", i);
    }
    mujoco_put(&t, "  </worldbody>\n");
    if (tendons && s->spring_count > 0) {
        mujoco_put(&t, "  <tendon>\n");
        for (size_t k = 0; k < s->spring_count; ++k) {
            const sb_spring *sp = &s->springs[k];
            mujoco_put(&t,
                "    <spatial name=\"s%zu\" stiffness=\"%.17g\" springlength=\"%.17g\" damping=\"%.17g\">\n"
                "      <site site=\"p%u\"/>\n      <site site=\"p%u\"/>\n    </spatial>\n",
                k, sp->k, sp->rest, sp->damping, sp->a, sp->b);
        }
        mujoco_put(&t, "  </tendon>\n");
    }
    mujoco_put(&t, "</mujoco>\n");
    if (t.failed) {
        free(t.s);
        return NULL;
    }
    return t.s;
}

/* Loads MJCF text through the virtual file system (mjVFS is about 2 MB:
 * on the heap). NULL with MuJoCo's message in err. */
static mjModel *load_mjcf_parts(const char *const *parts, size_t count, char *err, size_t err_size)
{
    mjVFS *vfs = malloc(sizeof *vfs);
    if (!vfs) {
        snprintf(err, err_size, "out of memory for MuJoCo's virtual file system");
        return NULL;
    }
    mj_defaultVFS(vfs);
    mjModel *m = NULL;
    size_t k = 0;
    for (; k < count; ++k) { /* part 0 "scene.xml", part k "part<k>.xml" (mujoco_bodies.h) */
        char name[32];
        snprintf(name, sizeof name, k ? "part%zu.xml" : "scene.xml", k);
        const int length = (int)strlen(parts[k]);
        if (mj_makeEmptyFileVFS(vfs, name, length) != 0) {
            snprintf(err, err_size, "MuJoCo's virtual file system refused part %zu of the model (%zu parts)", k, count);
            break;
        }
        memcpy(vfs->filedata[mj_findFileVFS(vfs, name)], parts[k], (size_t)length);
    }
    if (k == count) {
        char message[1000] = "";
        m = mj_loadXML("scene.xml", vfs, message, sizeof message);
        if (!m)
            snprintf(err, err_size, "MuJoCo refused the scene's model: %s", message);
    }
    mj_deleteVFS(vfs);
    free(vfs);
    return m;
}

static mjModel *load_mjcf(const char *xml, char *err, size_t err_size) { return load_mjcf_parts(&xml, 1, err, err_size); }

/* ---- the engine ------------------------------------------------------------ */

static void mujoco_destroy(sb_instance *inst)
{
    if (!inst)
        return;
    unregister_live(inst);
    jmp_buf jump;
    error_jump = &jump;
    if (setjmp(jump) == 0) {
        if (inst->data)
            mj_deleteData(inst->data);
        if (inst->model)
            mj_deleteModel(inst->model);
    }
    error_jump = NULL;
    free(inst->qadr), free(inst->x), free(inst->v), free(inst->f);
    mujoco_tree_free(&inst->tree);
    free(inst);
}

static int method_index(const char *method)
{
    for (size_t k = 0; k < METHOD_COUNT; ++k)
        if (strcmp(method, mujoco_methods[k].name) == 0)
            return (int)k;
    return -1;
}

/* The rigid methods' options: cone=pyramidal|elliptic, impedance=D (solimp
 * d in [0.0001, 0.9999]), timeconst=T (s, > 0). */
static int parse_contact_options(const char *method, const sb_option *options, size_t option_count,
                                 mujoco_contact_settings *out, char *err, size_t err_size)
{
    *out = mujoco_contact_settings_default();
    for (size_t i = 0; i < option_count; ++i) {
        const sb_option *o = &options[i];
        if (strcmp(o->name, "cone") == 0) {
            if (strcmp(o->value, "pyramidal") != 0 && strcmp(o->value, "elliptic") != 0) {
                snprintf(err, err_size, "option cone: expected pyramidal or elliptic, got \"%s\"", o->value);
                return -1;
            }
            out->elliptic = strcmp(o->value, "elliptic") == 0;
        } else if (strcmp(o->name, "impedance") == 0) {
            if (sb_adapter_option_positive(o, &out->impedance, err, err_size) != 0)
                return -1;
            if (!(out->impedance >= mjMINIMP && out->impedance <= mjMAXIMP)) {
                snprintf(err, err_size, "option impedance: expected a number in [%g, %g], got \"%s\"", mjMINIMP,
                         mjMAXIMP, o->value);
                return -1;
            }
        } else if (strcmp(o->name, "timeconst") == 0) {
            if (sb_adapter_option_positive(o, &out->timeconst, err, err_size) != 0)
                return -1;
        } else {
            snprintf(err, err_size, "method %s has no option \"%s\" (options: cone, impedance, timeconst)", method,
                     o->name);
            return -1;
        }
    }
    return 0;
}

/* A scene of rigid bodies and joints (mujoco_bodies.c has the mapping). */
static sb_status create_bodies(const sb_scene *scene, int which, const sb_option *options, size_t option_count,
                               sb_instance **out, char *err, size_t err_size)
{
    const char *method = mujoco_methods[which].name;
    if (which >= 3) {
        snprintf(err, err_size, "method %s has no rigid bodies: use euler, rk4 or implicit", method);
        return SB_ERR_UNSUPPORTED;
    }
    mujoco_contact_settings contact;
    if (parse_contact_options(method, options, option_count, &contact, err, err_size) != 0)
        return SB_ERR_INVALID;
    const char *beside = scene->particle_count ? "particles" : scene->spring_count ? "springs"
                         : scene->drag > 0.0 ? "drag" : NULL;
    if (beside) {
        snprintf(err, err_size, "engine mujoco's rigid bodies take no %s beside them (bodies, joints and contacts only)",
                 beside);
        return SB_ERR_UNSUPPORTED;
    }
    install_handlers();
    sb_instance *inst = calloc(1, sizeof *inst);
    if (!inst) {
        snprintf(err, err_size, "out of memory");
        return SB_ERR_NOMEM;
    }
    inst->scene = scene;
    inst->contacts = scene->collider_count > 0 || scene->contact.pairs;
    inst->contact = contact;
    static const char *const integrators[3] = {"Euler", "RK4", "implicit"};
    sb_status status;
    mujoco_files files;
    if (mujoco_bodies_mjcf(scene, integrators[which], &contact, &inst->tree, &files, &status, err, err_size) != 0) {
        mujoco_destroy(inst);
        return status;
    }
    const char **parts = malloc(files.count * sizeof *parts);
    if (!parts) {
        mujoco_files_free(&files);
        mujoco_destroy(inst);
        snprintf(err, err_size, "out of memory");
        return SB_ERR_NOMEM;
    }
    for (size_t k = 0; k < files.count; ++k)
        parts[k] = files.part[k].s;
    jmp_buf jump;
    error_jump = &jump;
    if (setjmp(jump) != 0) {
        error_jump = NULL;
        free(parts);
        mujoco_files_free(&files);
        mujoco_destroy(inst);
        snprintf(err, err_size, "%s", error_text);
        return SB_ERR_INTERNAL;
    }
    inst->model = load_mjcf_parts(parts, files.count, err, err_size);
    free(parts);
    mujoco_files_free(&files);
    if (inst->model)
        inst->data = mj_makeData(inst->model);
    if (inst->model && !inst->data)
        snprintf(err, err_size, "out of memory for MuJoCo's data");
    status = inst->data ? SB_OK : SB_ERR_INTERNAL;
    if (status == SB_OK && mujoco_tree_attach(&inst->tree, scene, inst->model, inst->data, err, err_size) != 0)
        status = SB_ERR_INTERNAL;
    error_jump = NULL;
    if (status != SB_OK) {
        mujoco_destroy(inst);
        return status;
    }
    *out = inst;
    return SB_OK;
}

static sb_status mujoco_create(const sb_scene *scene, const char *method, const sb_option *options,
                               size_t option_count, sb_instance **out, char *err, size_t err_size)
{
    *out = NULL;
    const int which = method_index(method);
    if (which < 0) {
        snprintf(err, err_size, "engine mujoco has no method \"%s\"", method);
        return SB_ERR_INVALID;
    }
    if (mujoco_scene_body_count(scene) > 0)
        return create_bodies(scene, which, options, option_count, out, err, err_size);
    if (option_count > 0) {
        snprintf(err, err_size, "method %s has no option \"%s\" (it takes none)",
                 method, options[0].name);
        return SB_ERR_INVALID;
    }
    if (scene->collider_count > 0 || scene->contact.pairs) {
        /* the rigid methods claim planes, sphere contacts, restitution and
         * friction for their bodies: particles are refused here, naming
         * what the scene needs as the host would */
        char needs[160] = "";
        static const struct { uint64_t cap; const char *name; } kinds[] = {
            {SB_CAP_PLANE, "plane_collider"},   {SB_CAP_SPHERE_COLLIDER, "sphere_collider"},
            {SB_CAP_BOX_COLLIDER, "box_collider"}, {SB_CAP_SPHERE_CONTACTS, "sphere_contacts"},
            {SB_CAP_RESTITUTION, "restitution"}, {SB_CAP_FRICTION, "friction"}};
        uint64_t wanted = scene->contact.pairs ? SB_CAP_SPHERE_CONTACTS : 0;
        for (size_t k = 0; k < scene->collider_count; ++k)
            wanted |= scene->colliders[k].type == SB_COLLIDER_PLANE    ? SB_CAP_PLANE
                      : scene->colliders[k].type == SB_COLLIDER_SPHERE ? SB_CAP_SPHERE_COLLIDER
                                                                       : SB_CAP_BOX_COLLIDER;
        wanted |= (scene->contact.restitution > 0.0 ? SB_CAP_RESTITUTION : 0) |
                  (scene->contact.friction > 0.0 ? SB_CAP_FRICTION : 0);
        for (size_t k = 0; k < sizeof kinds / sizeof kinds[0]; ++k)
            if (wanted & kinds[k].cap)
                snprintf(needs + strlen(needs), sizeof needs - strlen(needs), "%s%s", needs[0] ? ", " : "",
                         kinds[k].name);
        snprintf(err, err_size,
                 "engine mujoco, method %s cannot express: %s for particles (MuJoCo's contacts are soft, solref and "
                 "solimp, with no coefficient of restitution; only its rigid bodies collide)",
                 method, needs);
        return SB_ERR_UNSUPPORTED;
    }
    install_handlers();
    sb_instance *inst = calloc(1, sizeof *inst);
    const size_t n = scene->particle_count, dof = n * (size_t)scene->dim;
    if (!inst) {
        snprintf(err, err_size, "out of memory");
        return SB_ERR_NOMEM;
    }
    inst->scene = scene;
    inst->forces = which >= 3;
    inst->qadr = malloc(sizeof(int) * (n ? n : 1));
    inst->x = calloc(dof + 1, sizeof(double));
    inst->v = calloc(dof + 1, sizeof(double));
    inst->f = calloc(dof + 1, sizeof(double));
    char *xml = inst->qadr && inst->x && inst->v && inst->f ? scene_mjcf(scene, !inst->forces) : NULL;
    if (!xml) {
        mujoco_destroy(inst);
        snprintf(err, err_size, "out of memory for the model of %zu particles", n);
        return SB_ERR_NOMEM;
    }
    jmp_buf jump;
    error_jump = &jump;
    if (setjmp(jump) != 0) {
        error_jump = NULL;
        free(xml);
        mujoco_destroy(inst);
        snprintf(err, err_size, "%s", error_text);
        return SB_ERR_INTERNAL;
    }
    inst->model = load_mjcf(xml, err, err_size);
    free(xml);
    if (inst->model)
        inst->data = mj_makeData(inst->model);
    error_jump = NULL;
    if (!inst->model || !inst->data) {
        if (inst->model && !inst->data)
            snprintf(err, err_size, "out of memory for MuJoCo's data");
        mujoco_destroy(inst);
        return SB_ERR_INTERNAL;
    }
    static const int integrators[3] = {mjINT_EULER, mjINT_RK4, mjINT_IMPLICIT};
    inst->model->opt.integrator = integrators[which % 3];
    int next = 0;
    for (size_t i = 0; i < n; ++i) {
        const sb_particle *p = &scene->particles[i];
        inst->qadr[i] = p->fixed ? -1 : next;
        for (int c = 0; !p->fixed && c < scene->dim; ++c)
            inst->data->qvel[next + c] = p->v[c];
        next += p->fixed ? 0 : scene->dim;
    }
    if (inst->forces && register_live(inst) != 0) {
        mujoco_destroy(inst);
        snprintf(err, err_size, "more than %d MuJoCo forces instances at once", MAX_LIVE);
        return SB_ERR_UNSUPPORTED;
    }
    *out = inst;
    return SB_OK;
}

static sb_status mujoco_read_state(sb_instance *inst, double *positions, double *velocities)
{
    const sb_scene *s = inst->scene;
    const size_t dim = (size_t)s->dim;
    const double lost = inst->diverged ? NAN : 0.0;
    for (size_t i = 0; i < s->particle_count; ++i) {
        const int q = inst->qadr[i];
        for (size_t c = 0; c < dim; ++c) {
            if (positions)
                positions[i * dim + c] = s->particles[i].x[c] + (q >= 0 ? inst->data->qpos[q + (int)c] : 0.0) + lost;
            if (velocities)
                velocities[i * dim + c] = (q >= 0 ? inst->data->qvel[q + (int)c] : 0.0) + lost;
        }
    }
    return SB_OK;
}

/* MuJoCo's refsafe keeps a positive solref's time constant at 2 h or more;
 * the direct solref (-1/T^2, -2 zeta/T) the adapter writes (mujoco_bodies.c)
 * gets the same here: T = max(timeconst, 2 h), so h w0 <= 1/2 and h B =
 * 2 zeta h / T <= zeta <= 1, and the step stays stable at any h. At T =
 * 0.02 s nothing changes for h <= 0.01 s. */
static void step_solref(sb_instance *inst, double h)
{
    if (!inst->contacts || h == inst->solref_h)
        return;
    const double T = fmax(inst->contact.timeconst, 2.0 * h);
    const double zeta = mujoco_damping_ratio(inst->scene->contact.restitution);
    for (int g = 0; g < inst->model->ngeom; ++g) {
        inst->model->geom_solref[mjNREF * g] = -1.0 / (T * T);
        inst->model->geom_solref[mjNREF * g + 1] = -2.0 * zeta / T;
    }
    inst->solref_h = h;
}

static sb_status mujoco_step(sb_instance *inst, double h, char *err, size_t err_size)
{
    if (inst->diverged)
        return SB_OK;
    step_solref(inst, h);
    jmp_buf jump;
    error_jump = &jump;
    if (setjmp(jump) != 0) {
        error_jump = NULL;
        snprintf(err, err_size, "%s", error_text);
        return SB_ERR_INTERNAL;
    }
    inst->model->opt.timestep = h;
    mj_step(inst->model, inst->data);
    error_jump = NULL;
    /* MuJoCo resets a state with a bad number and goes on: that run diverged */
    const mjWarningStat *w = inst->data->warning;
    if (w[mjWARN_BADQACC].number || w[mjWARN_BADQVEL].number || w[mjWARN_BADQPOS].number)
        inst->diverged = 1;
    return SB_OK;
}

static sb_status mujoco_read_bodies(sb_instance *inst, sb_body_state *out)
{
    const size_t n = inst->tree.count;
    if (n == 0)
        return SB_OK;
    jmp_buf jump;
    error_jump = &jump;
    if (setjmp(jump) != 0) {
        error_jump = NULL;
        return SB_ERR_INTERNAL;
    }
    mujoco_bodies_read(&inst->tree, inst->model, inst->data, out);
    error_jump = NULL;
    if (inst->diverged) /* MuJoCo reset the state: the run diverged */
        for (size_t i = 0; i < n; ++i)
            for (int k = 0; k < 4; ++k) {
                out[i].q[k] = NAN;
                if (k < 3)
                    out[i].x[k] = out[i].v[k] = out[i].omega[k] = NAN;
            }
    return SB_OK;
}

static char mujoco_version[32];

static sb_engine mujoco_engine = {
    SB_ABI_MAJOR, SB_ABI_MINOR, (uint32_t)sizeof(sb_engine), "mujoco", mujoco_version,
    SB_PRECISION_DOUBLE, MUJOCO_CAPS | MUJOCO_RIGID_CAPS, (uint32_t)METHOD_COUNT, mujoco_methods,
    mujoco_create, mujoco_step, mujoco_read_state, mujoco_destroy, NULL,
    0, NULL, NULL, 0, NULL, NULL, mujoco_read_bodies};

SB_PLUGIN_EXPORT const sb_engine *sb_plugin_entry(uint32_t host_abi_major, uint32_t host_abi_minor)
{
    (void)host_abi_major;
    (void)host_abi_minor;
    snprintf(mujoco_version, sizeof mujoco_version, "%s", mj_versionString());
    mujoco_engine.precision = sizeof(mjtNum) == sizeof(double) ? SB_PRECISION_DOUBLE : SB_PRECISION_FLOAT;
    return &mujoco_engine;
}
