/* stepbench harness — how a small perturbation of the start grows: the
 * evidence the stability search weighs beside the bound of DESIGN.md §6.
 *
 * A run can stay inside 10 x the scene size while it is unstable, when a
 * nonlinearity caps its growth (a radial spring swinging through its
 * anchor). The same run from a start moved by 1e-9 of the scene size tells
 * them apart: the difference δ(t) of the two runs follows the linearised
 * dynamics of the method, so it decays or stays level in a stable run and
 * grows by the method's growth per step in an unstable one. Two tests read
 * δ(t):
 *
 *  - the million-fold test: δ reaching 1e-3 of the scene size (a 1e6-fold
 *    growth; in float, below) is not stable, whatever the growth rate;
 *  - the growth-rate test: δ's envelope over the last third of the run
 *    against its envelope over the first third, G = ln(last / first), is
 *    the growth over the two thirds between their centres; a G more than
 *    ln 1.5 beyond the scene's own (the same statistic on the exact
 *    dynamics: the closed form of the perturbed scene, or the converged
 *    rk4 run, never below 0) is not stable. It catches the slow growth just
 *    past a limit — forward Euler on a damped oscillator grows by 2ζ²ε a
 *    step at (1 + ε) times its limit, 4·10⁻⁴ at ε = 2 %, 1.7-fold in 2000
 *    steps — which a nonlinearity caps long before it is a million-fold.
 *
 * Envelopes are maxima of δ over the samples of a third. The samples fall
 * at pseudo-random steps (one in each of GROWTH_SAMPLES equal stretches),
 * so an oscillation of δ whose period is near a multiple of the sample
 * spacing (symplectic Euler near its limit turns by almost π a step) is
 * seen at every phase instead of aliased into a slow beat.
 */
#ifndef STEPBENCH_PERTURBATION_H
#define STEPBENCH_PERTURBATION_H

#include <stddef.h>
#include <stdint.h>

#include "simulate.h"
#include "stepbench/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

/// The perturbation, of the scene size, on every coordinate the motion
/// reaches, and how far it may grow (the million-fold test): 1e-9 and
/// 1e-3 in double. In float 1e-9 of a metre-sized scene is below one ulp
/// and perturbs nothing, and round-off alone moves two runs about
/// sqrt(steps) ulps apart (5e-6 of the scene in 2000 steps): there the
/// perturbation is 1e-4, twenty times that, and may grow to 1e-1 (a
/// thousand-fold) -- a capped instability still ends O(the scene size) apart.
#define SB_PERTURBATION 1e-9
#define SB_PERTURBATION_GROWN 1e-3
#define SB_PERTURBATION_FLOAT 1e-4
#define SB_PERTURBATION_GROWN_FLOAT 1e-1
#define SB_GROWTH_SAMPLES 120       ///< samples of a growth run (40 a third)
#define SB_GROWTH_EXCESS 0.405465108108164 ///< ln 1.5: the growth beyond the scene's own that is not stable

/// A copy of the scene's particles with every free one moved by `delta`
/// (m) along the axes its motion can reach (signs varying so no mode is
/// missed); the caller frees it. NULL when out of memory.
sb_particle *sb_perturbed_particles(const sb_scene *scene, double delta);

/// A copy of the scene's rigid bodies, each turned by delta / SB_BODY_ARM
/// rad about an axis of its own (about z in 2-D), so the axis tips the
/// harness follows move by `delta` (m); only for bodies without joints (a
/// turned body would break them). The caller frees it; NULL when out of
/// memory.
sb_body *sb_perturbed_bodies(const sb_scene *scene, double delta);

/// The sample steps of a growth run of `steps` steps: SB_GROWTH_SAMPLES
/// strictly increasing steps in [0, steps], the first 0 and the last
/// `steps`, the others at a pseudo-random step of their stretch. Fewer when
/// the run has fewer steps (then every step). Returns the count.
size_t sb_growth_sample_steps(int64_t steps, int64_t *out);

/// What δ(t) of two runs did.
typedef struct sb_growth {
    double apart;      ///< largest δ over the samples, m
    double growth;     ///< G = ln(envelope of the last third / envelope of the first third); -inf: decayed to 0
    double span_steps; ///< steps between the two thirds' centres
    double per_step;   ///< exp(G / span_steps): the growth factor a step (0: decayed to nothing)
} sb_growth;

/// δ_k = the largest particle distance between samples k of `a` and `b`
/// (two runs of the same sample steps), read into the figures above. An
/// envelope of 0 (a run that does not move) counts as no growth.
sb_growth sb_growth_of(const double *xa, const double *xb, size_t samples, size_t dof, const sb_scene *scene,
                       const int64_t *steps);

/// The scene's own growth between `scene` and its perturbed copy `near`
/// when both have a closed form, evaluated at the sample steps of dt: 0 and
/// the figures in *own, or -1 (no closed form for one of them).
int sb_growth_of_closed_form(const sb_scene *scene, const sb_scene *near, double dt, const int64_t *steps,
                             size_t samples, sb_growth *own);

#ifdef __cplusplus
}
#endif

#endif
