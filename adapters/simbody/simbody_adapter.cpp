// Simbody 3.7 (double) as a stepbench engine.
//
// Mapping of a scene:
//   - each free particle is a MobilizedBody::Translation on Ground with a
//     point mass (the particle's mass, unit inertia that never matters: a
//     translation mobilizer does not rotate); its generalized coordinates q
//     are its position, its speeds u its velocity. Pinned particles are
//     stations of Ground;
//   - gravity is Force::UniformGravity; each spring a
//     Force::TwoPointLinearSpring (k, rest length) plus, when damped, a
//     Force::TwoPointLinearDamper (c along the line); drag a
//     Force::GlobalDamper (-c u on every mobility: -c v). Simbody evaluates
//     all of them at every stage of its integrators;
//   - one method per integrator, each with a fixed step: h per call, the
//     integrator stepped with stepTo until its time reaches the call's
//     target (the first stepTo of a run only initialises). With the option
//     accuracy=TOL the same integrator controls its own error instead, to
//     that relative accuracy, and the counter integrator_steps says how many
//     steps it took; `cpodes` (variable-order BDF/Adams) has no fixed step
//     and runs error-controlled to 1e-8 unless given another accuracy.
//     Error-controlled, the last step before a call's time is shortened to
//     land on it (every state read is a step's); interpolate=on is
//     Simbody's own default instead: it keeps its steps and reports its
//     interpolant at the call's time (the probe ran that way);
//   - rigid bodies and joints (simbody_bodies.cpp): a tree of Free (Planar
//     in 2-D), Pin and Ball mobilizers on Ground, under UniformGravity; the
//     same methods step them, with the same options;
//   - contacts of rigid bodies (simbody_contacts.cpp): Simbody's compliant
//     contact (CompliantContactSubsystem): Hertz/Hunt-Crossley spheres on
//     planes and on each other, a brick-half-space penalty for boxes on
//     planes, Stribeck friction (vt 0.01 m/s); restitution only 0 or 1 (its
//     Hunt-Crossley restitution depends on the impact speed), no capsule,
//     no box against another body; the option transition_velocity=V sets
//     the friction's vt (m/s; a held body creeps at a fraction of it, and
//     the friction's slope mu N / vt stiffens the equations as it drops).
//     Particles collide with nothing here: a particle scene with colliders
//     or contacts is refused with the capabilities it lacks.
// Simbody is slow for these scenes (tens of microseconds a step for one
// particle) but it is a reference nobody here wrote. A spring whose two
// ends meet has no direction: Simbody throws, and the step fails with its
// message. Every entry point catches C++ exceptions at the extern "C" edge.
#include <Simbody.h>

#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <new>
#include <string>
#include <vector>

extern "C" {
#include "adapter_common.h"
}

#include "simbody_bodies.h"
#include "simbody_contacts.h"

namespace {

// What the particle path expresses, and what rigid bodies add (contacts).
constexpr uint64_t kParticleCaps = SB_CAP_DIM2 | SB_CAP_DIM3 | SB_CAP_SPRINGS | SB_CAP_SPRING_DAMPING | SB_CAP_DRAG |
                                   SB_CAP_PINNED;
constexpr uint64_t kCaps = kParticleCaps | SB_CAP_RIGID_BODIES | SB_CAP_HINGE_JOINTS | SB_CAP_BALL_JOINTS |
                           SB_CAP_PLANE | SB_CAP_SPHERE_CONTACTS | SB_CAP_FRICTION | SB_CAP_RESTITUTION;

// What every method does with rigid bodies (simbody_bodies.cpp): the same
// integrator on Free/Pin/Ball mobilizers, equations exact.
#define SB_SIMBODY_BODIES                                                                                         \
    "; bodies: Free/Pin/Ball mobilizers (reduced), exact gyroscopic term, no damping or caps; contacts: "          \
    "CompliantContactSubsystem, spheres Hertz/Hunt-Crossley E 1e8 Pa (pair), boxes brick-half-space penalty "      \
    "k 1e5 N/m per face vertex (pair), dissipation c 20 s/m for e = 0 and 0 for e = 1 (other e refused), "         \
    "Stribeck friction mu_s = mu_d = mu, mu_v 0, transition velocity 0.01 m/s (option transition_velocity; held "  \
    "bodies creep), a cone per point, combine 2 mu1 mu2/(mu1 + mu2); compliant forces: no iterations, slop, "      \
    "Baumgarte or CCD; no capsules, no box against another body, no sleeping"
#define SB_SIMBODY_FIXED "fixed step (accuracy=TOL: error-controlled, interpolate=on: Simbody's interpolant)"

const sb_method kMethods[] = {
    {"explicit_euler", "ExplicitEulerIntegrator, " SB_SIMBODY_FIXED SB_SIMBODY_BODIES, 1, kCaps},
    {"semi_explicit_euler",
     "SemiExplicitEulerIntegrator: u first, then q with the new u, fixed step" SB_SIMBODY_BODIES, 1, kCaps},
    {"semi_explicit_euler2", "SemiExplicitEuler2Integrator, " SB_SIMBODY_FIXED SB_SIMBODY_BODIES, 1, kCaps},
    {"rk2", "RungeKutta2Integrator (Heun's trapezoid), " SB_SIMBODY_FIXED SB_SIMBODY_BODIES, 2, kCaps},
    {"rk3", "RungeKutta3Integrator, " SB_SIMBODY_FIXED SB_SIMBODY_BODIES, 3, kCaps},
    {"rk_merson", "RungeKuttaMersonIntegrator, " SB_SIMBODY_FIXED SB_SIMBODY_BODIES, 4, kCaps},
    {"rk_feldberg", "RungeKuttaFeldbergIntegrator, " SB_SIMBODY_FIXED SB_SIMBODY_BODIES, 4, kCaps},
    {"verlet", "VerletIntegrator, " SB_SIMBODY_FIXED SB_SIMBODY_BODIES, 2, kCaps},
    {"cpodes",
     "CPodesIntegrator (variable-order BDF/Adams), error-controlled only: accuracy=TOL, default 1e-8" SB_SIMBODY_BODIES,
     0, kCaps},
};
constexpr size_t kMethodCount = sizeof kMethods / sizeof kMethods[0];

// The message in err, on one line: SimTK's exceptions span several ("SimTK
// Exception thrown at X:\n  Integrator step failed ... because:\n..."), so
// every run of white space becomes one space.
void copy_error(char *err, size_t size, const std::string &text)
{
    std::string line;
    for (const char c : text) {
        const bool space = std::isspace(static_cast<unsigned char>(c)) != 0;
        if (space && (line.empty() || line.back() == ' '))
            continue;
        line += space ? ' ' : c;
    }
    while (!line.empty() && line.back() == ' ')
        line.pop_back();
    std::snprintf(err, size, "%s", line.c_str());
}

}  // namespace

struct sb_instance {
    const sb_scene *scene = nullptr;  // borrowed: the host keeps it alive
    SimTK::MultibodySystem system;
    SimTK::SimbodyMatterSubsystem matter{system};
    SimTK::GeneralForceSubsystem forces{system};
    std::vector<SimTK::MobilizedBodyIndex> bodies;  // invalid for pinned particles
    std::unique_ptr<SimTK::Integrator> integrator;  // made at the first step, for its h
    size_t which = 0;               // the method's integrator (kMethods)
    double accuracy = 0.0;          // > 0: error-controlled to it (accuracy=TOL)
    bool interpolate = false;       // interpolate=on: report interpolants (Simbody's own default)
    double built_for = 0.0;         // the h the integrator was made for
    SimTK::State initial;           // the state a run starts from
    sb_simbody::BodyTree tree;      // a scene of rigid bodies: where each body is
    sb_simbody::ContactSubsystems contacts;  // a body scene with contacts: its subsystems
};

namespace {

// SemiExplicitEuler keeps the step size it was built with (setFixedStepSize
// does not change it): it is built for the run's h.
std::unique_ptr<SimTK::Integrator> make_integrator(size_t which, SimTK::MultibodySystem &system, double h)
{
    switch (which) {
    case 0: return std::make_unique<SimTK::ExplicitEulerIntegrator>(system);
    case 1: return std::make_unique<SimTK::SemiExplicitEulerIntegrator>(system, h);
    case 2: return std::make_unique<SimTK::SemiExplicitEuler2Integrator>(system);
    case 3: return std::make_unique<SimTK::RungeKutta2Integrator>(system);
    case 4: return std::make_unique<SimTK::RungeKutta3Integrator>(system);
    case 5: return std::make_unique<SimTK::RungeKuttaMersonIntegrator>(system);
    case 6: return std::make_unique<SimTK::RungeKuttaFeldbergIntegrator>(system);
    case 7: return std::make_unique<SimTK::VerletIntegrator>(system);
    default: return std::make_unique<SimTK::CPodesIntegrator>(system);
    }
}

SimTK::Vec3 vec3(const double *x, int dim) { return SimTK::Vec3(x[0], x[1], dim == 3 ? x[2] : 0.0); }

// A scene of rigid bodies and joints (simbody_bodies.cpp): its tree of
// mobilizers under uniform gravity.
sb_status create_bodies(const sb_scene *scene, size_t which, double accuracy, bool interpolate, double transition,
                        sb_instance **out, char *err, size_t err_size)
{
    sb_status status = sb_simbody::check_body_scene(*scene, err, err_size);
    if (status == SB_OK)
        status = sb_simbody::check_contacts(*scene, kMethods[which].name, err, err_size);
    if (status != SB_OK)
        return status;
    auto inst = std::make_unique<sb_instance>();
    inst->scene = scene;
    SimTK::Force::UniformGravity(inst->forces, inst->matter, vec3(scene->gravity, scene->dim));
    status = sb_simbody::build_bodies(*scene, inst->matter, inst->tree, err, err_size);
    if (status != SB_OK)
        return status;
    sb_simbody::add_contacts(*scene, inst->system, inst->matter, inst->tree, transition, inst->contacts);
    inst->system.realizeTopology();
    SimTK::State state = inst->system.getDefaultState();
    status = sb_simbody::fit_initial_state(*scene, inst->system, inst->matter, inst->tree, state, err, err_size);
    if (status != SB_OK)
        return status;
    inst->which = which;
    inst->accuracy = accuracy;
    inst->interpolate = interpolate;
    inst->initial = state;
    *out = inst.release();
    return SB_OK;
}

sb_status create(const sb_scene *scene, const char *method, const sb_option *options, size_t option_count,
                 sb_instance **out, char *err, size_t err_size)
{
    size_t which = kMethodCount;
    for (size_t k = 0; k < kMethodCount; ++k)
        if (std::strcmp(method, kMethods[k].name) == 0)
            which = k;
    if (which == kMethodCount) {
        std::snprintf(err, err_size, "engine simbody has no method \"%s\"", method);
        return SB_ERR_INVALID;
    }
    double accuracy = 0.0, transition = sb_simbody::kTransitionVelocity;
    int interpolate = 0;
    for (size_t i = 0; i < option_count; ++i) {
        if (std::strcmp(options[i].name, "accuracy") == 0) {
            if (sb_adapter_option_positive(&options[i], &accuracy, err, err_size) != 0)
                return SB_ERR_INVALID;
        } else if (std::strcmp(options[i].name, "interpolate") == 0) {
            if (sb_adapter_option_on_off(&options[i], &interpolate, err, err_size) != 0)
                return SB_ERR_INVALID;
        } else if (std::strcmp(options[i].name, "transition_velocity") == 0) {
            if (sb_adapter_option_positive(&options[i], &transition, err, err_size) != 0)
                return SB_ERR_INVALID;
        } else {
            std::snprintf(err, err_size,
                          "method %s has no option \"%s\" (options: accuracy, interpolate, transition_velocity)",
                          method, options[i].name);
            return SB_ERR_INVALID;
        }
    }
    if (which == 8 && accuracy == 0.0)
        accuracy = 1e-8;  // CPodes has no fixed step: error-controlled, 1e-8 unless told
    if (interpolate && accuracy == 0.0) {
        std::snprintf(err, err_size,
                      "option interpolate: method %s steps fixed, landing on every call's time; interpolation needs "
                      "accuracy=TOL",
                      method);
        return SB_ERR_INVALID;
    }
    if (sb_simbody::scene_has_bodies(*scene))
        return create_bodies(scene, which, accuracy, interpolate != 0, transition, out, err, err_size);
    // Particles collide with nothing here (only rigid bodies do): the
    // capabilities a particle scene lacks, named as the host names them.
    if (const uint64_t lacking = sb_scene_needs(scene) & ~kParticleCaps) {
        char names[256] = "";
        for (unsigned bit = 0; bit < SB_CAP_COUNT; ++bit)
            if (lacking & (1ull << bit)) {
                const size_t used = std::strlen(names);
                std::snprintf(names + used, sizeof names - used, "%s%s", used ? ", " : "", sb_capability_name(bit));
            }
        std::snprintf(err, err_size,
                      "engine simbody, method %s cannot express: %s (for particles; rigid bodies collide)", method,
                      names);
        return SB_ERR_UNSUPPORTED;
    }
    auto inst = std::make_unique<sb_instance>();
    inst->scene = scene;
    SimTK::Force::UniformGravity(inst->forces, inst->matter, vec3(scene->gravity, scene->dim));
    if (scene->drag > 0.0)
        SimTK::Force::GlobalDamper(inst->forces, inst->matter, scene->drag);
    SimTK::MobilizedBody &ground = inst->matter.Ground();
    for (size_t i = 0; i < scene->particle_count; ++i) {
        const sb_particle &p = scene->particles[i];
        if (p.fixed) {
            inst->bodies.emplace_back();
            continue;
        }
        SimTK::Body::Rigid body(SimTK::MassProperties(p.mass, SimTK::Vec3(0), SimTK::UnitInertia(1)));
        SimTK::MobilizedBody::Translation mobilized(ground, SimTK::Transform(), body, SimTK::Transform());
        inst->bodies.push_back(mobilized.getMobilizedBodyIndex());
    }
    // A spring's end: the particle's body at its origin, or Ground at the pinned particle.
    auto end = [&](uint32_t i, SimTK::Vec3 &station) -> const SimTK::MobilizedBody & {
        if (scene->particles[i].fixed) {
            station = vec3(scene->particles[i].x, scene->dim);
            return inst->matter.Ground();
        }
        station = SimTK::Vec3(0);
        return inst->matter.getMobilizedBody(inst->bodies[i]);
    };
    for (size_t k = 0; k < scene->spring_count; ++k) {
        const sb_spring &sp = scene->springs[k];
        SimTK::Vec3 sa, sb;
        const SimTK::MobilizedBody &a = end(sp.a, sa), &b = end(sp.b, sb);
        SimTK::Force::TwoPointLinearSpring(inst->forces, a, sa, b, sb, sp.k, sp.rest);
        if (sp.damping > 0.0)
            SimTK::Force::TwoPointLinearDamper(inst->forces, a, sa, b, sb, sp.damping);
    }
    inst->system.realizeTopology();
    SimTK::State state = inst->system.getDefaultState();
    for (size_t i = 0; i < scene->particle_count; ++i) {
        if (!inst->bodies[i].isValid())
            continue;
        const SimTK::MobilizedBody &mb = inst->matter.getMobilizedBody(inst->bodies[i]);
        mb.setQToFitTranslation(state, vec3(scene->particles[i].x, scene->dim));
        mb.setUToFitLinearVelocity(state, vec3(scene->particles[i].v, scene->dim));
    }
    inst->which = which;
    inst->accuracy = accuracy;
    inst->interpolate = interpolate != 0;
    inst->initial = state;
    *out = inst.release();
    return SB_OK;
}

// A new integrator for h, starting where the run is (or at its start).
void build_integrator(sb_instance *inst, double h)
{
    const SimTK::State from = inst->integrator ? inst->integrator->getState() : inst->initial;
    std::unique_ptr<SimTK::Integrator> integ = make_integrator(inst->which, inst->system, h);
    // Off unless interpolate=on: every state returned is a step's, the last
    // step shortened to land on the call's time. On (Simbody's default) the
    // integrator keeps its own steps and returns an interpolant between them.
    integ->setAllowInterpolation(inst->interpolate);
    if (inst->accuracy > 0.0)
        integ->setAccuracy(inst->accuracy);
    integ->setInternalStepLimit(100000000);
    // Kept only once initialised: Debian's Simbody asserts (aborts) when an
    // uninitialised integrator is asked for its counters.
    integ->initialize(from);
    inst->integrator = std::move(integ);
    inst->built_for = h;
}

sb_status step(sb_instance *inst, double h, char *err, size_t err_size)
{
    if (!inst->integrator || (inst->which == 1 && h != inst->built_for))
        build_integrator(inst, h);
    SimTK::Integrator &integ = *inst->integrator;
    // Simbody's own time plus h: with a fixed step the integrator lands on it
    // exactly, where a separately summed target could be an ulp beyond and
    // cost a second, ulp-long step.
    const double target = integ.getTime() + h;
    if (inst->accuracy == 0.0)
        integ.setFixedStepSize(h);
    // The first stepTo of a run only initialises and returns at once.
    for (int tries = 0; integ.getTime() < target && tries < 3; ++tries) {
        if (integ.stepTo(target) == SimTK::Integrator::EndOfSimulation) {
            copy_error(err, err_size, "Simbody ended the run: " +
                                          integ.getTerminationReasonString(integ.getTerminationReason()));
            return SB_ERR_NUMERIC;
        }
    }
    if (integ.getTime() < target) {
        std::snprintf(err, err_size, "Simbody did not reach t = %.17g s (stopped at %.17g s)", target, integ.getTime());
        return SB_ERR_NUMERIC;
    }
    return SB_OK;
}

sb_status read_bodies(sb_instance *inst, sb_body_state *out)
{
    if (inst->tree.mobilized.empty())
        return SB_OK;  // a particle scene has no bodies
    const SimTK::State &state = inst->integrator ? inst->integrator->getState() : inst->initial;
    sb_simbody::read_bodies(*inst->scene, inst->system, inst->matter, inst->tree, state, out);
    return SB_OK;
}

sb_status read_state(sb_instance *inst, double *positions, double *velocities)
{
    const sb_scene *s = inst->scene;
    const SimTK::State &state = inst->integrator ? inst->integrator->getState() : inst->initial;
    inst->system.realize(state, SimTK::Stage::Velocity);
    const size_t dim = (size_t)s->dim;
    for (size_t i = 0; i < s->particle_count; ++i) {
        SimTK::Vec3 x = vec3(s->particles[i].x, s->dim), v(0);
        if (inst->bodies[i].isValid()) {
            const SimTK::MobilizedBody &mb = inst->matter.getMobilizedBody(inst->bodies[i]);
            x = mb.getBodyOriginLocation(state);
            v = mb.getBodyOriginVelocity(state);
        }
        for (size_t d = 0; d < dim; ++d) {
            if (positions)
                positions[i * dim + d] = x[(int)d];
            if (velocities)
                velocities[i * dim + d] = v[(int)d];
        }
    }
    return SB_OK;
}

}  // namespace

extern "C" {

static sb_status simbody_create(const sb_scene *scene, const char *method, const sb_option *options,
                                size_t option_count, sb_instance **out, char *err, size_t err_size)
{
    *out = nullptr;
    try {
        return create(scene, method, options, option_count, out, err, err_size);
    } catch (const std::bad_alloc &) {
        copy_error(err, err_size, "out of memory building the Simbody system");
        return SB_ERR_NOMEM;
    } catch (const std::exception &e) {
        copy_error(err, err_size, std::string("Simbody: ") + e.what());
        return SB_ERR_INTERNAL;
    } catch (...) {
        copy_error(err, err_size, "Simbody raised an exception building the system");
        return SB_ERR_INTERNAL;
    }
}

static sb_status simbody_step(sb_instance *inst, double h, char *err, size_t err_size)
{
    try {
        return step(inst, h, err, err_size);
    } catch (const std::exception &e) {
        copy_error(err, err_size, std::string("Simbody: ") + e.what());
        return SB_ERR_NUMERIC;
    } catch (...) {
        copy_error(err, err_size, "Simbody raised an exception in its step");
        return SB_ERR_INTERNAL;
    }
}

static sb_status simbody_read_state(sb_instance *inst, double *positions, double *velocities)
{
    try {
        return read_state(inst, positions, velocities);
    } catch (...) {
        return SB_ERR_INTERNAL;
    }
}

static sb_status simbody_read_bodies(sb_instance *inst, sb_body_state *out)
{
    try {
        return read_bodies(inst, out);
    } catch (...) {
        return SB_ERR_INTERNAL;
    }
}

static void simbody_destroy(sb_instance *inst)
{
    try {
        delete inst;
    } catch (...) {
    }
}

static size_t simbody_counters(sb_instance *inst, sb_counter *out, size_t capacity)
{
    if (capacity >= 1) {
        out[0].name = "integrator_steps";
        try {
            out[0].value = inst->integrator ? (double)inst->integrator->getNumStepsTaken() : 0.0;
        } catch (...) {
            out[0].value = NAN;
        }
    }
    return 1;
}

static char simbody_version[32];

static sb_engine simbody_engine = {
    SB_ABI_MAJOR, SB_ABI_MINOR, (uint32_t)sizeof(sb_engine), "simbody", simbody_version,
    SB_PRECISION_DOUBLE, kCaps, (uint32_t)kMethodCount, kMethods,
    simbody_create, simbody_step, simbody_read_state, simbody_destroy, simbody_counters,
    0, nullptr, nullptr, 0, nullptr, nullptr, simbody_read_bodies};

SB_PLUGIN_EXPORT const sb_engine *sb_plugin_entry(uint32_t, uint32_t)
{
    int major = 0, minor = 0, build = 0;
    SimTK_version_simbody(&major, &minor, &build);
    std::snprintf(simbody_version, sizeof simbody_version, "%d.%d", major, minor);
    simbody_engine.precision = sizeof(SimTK::Real) == sizeof(double) ? SB_PRECISION_DOUBLE : SB_PRECISION_FLOAT;
    return &simbody_engine;
}

}  // extern "C"
