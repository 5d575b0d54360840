/* Closed-form references, recognised from a scene's content, and the
 * scene's mechanical energy.
 *
 * Ballistic with linear drag. Each free particle obeys m x'' = m g - c x',
 * i.e. x'' = g - k x' with k = c/m. With phi1(z) = (e^z - 1)/z and
 * phi2(z) = (e^z - 1 - z)/z^2 (both -> 1 and 1/2 as z -> 0):
 *     v(t) = v0 e^{-kt} + g t phi1(-kt)
 *     x(t) = x0 + v0 t phi1(-kt) + g t^2 phi2(-kt)
 * which for k = 0 is the parabola x0 + v0 t + g t^2/2, and never cancels.
 *
 * Damped oscillator. One coordinate y (distance from equilibrium) obeys
 * y'' + 2 a y' + w^2 y = 0 with a = c_total / 2m, w^2 = k/m. Put
 * s = a^2 - w^2 and C(t), S(t) with C' = s S, S' = C, C(0) = 1, S(0) = 0:
 *     under-damped (s < 0, b = sqrt(-s)):  C = cos bt,  S = sin(bt)/b
 *     critical     (s = 0):                C = 1,       S = t
 *     over-damped  (s > 0, g = sqrt(s)):   C = cosh gt, S = sinh(gt)/g
 * Then y(t) = e^{-at} (y0 C + (v0 + a y0) S) and
 *     y'(t) = e^{-at} (v0 C - (a v0 + w^2 y0) S),
 * as differentiation and C' = s S = (a^2 - w^2) S confirm. Over-damped
 * terms are formed as e^{(g-a)t} and e^{-(g+a)t} so nothing overflows.
 */
#include "stepbench/reference.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "stepbench/forces.h"

/* phi1(z) = (e^z - 1)/z, phi2(z) = (e^z - 1 - z)/z^2. For |z| < 0.1 the
 * Taylor series sum z^n/(n+1)! and z^n/(n+2)! to 15 terms (the next term
 * is below 1e-17 of the first); beyond, expm1 keeps the cancellation to
 * about one digit. */
static double phi1(double z)
{
    if (fabs(z) < 0.1) {
        double sum = 0.0, term = 1.0;
        for (int n = 0; n < 15; ++n) {
            sum += term;
            term *= z / (double)(n + 2);
        }
        return sum;
    }
    return expm1(z) / z;
}

static double phi2(double z)
{
    if (fabs(z) < 0.1) {
        double sum = 0.0, term = 0.5;
        for (int n = 0; n < 15; ++n) {
            sum += term;
            term *= z / (double)(n + 3);
        }
        return sum;
    }
    return (expm1(z) - z) / (z * z);
}

/* y(t), y'(t) of y'' + 2a y' + w2 y = 0 from y0, v0. */
static void oscillator(double a, double w2, double y0, double v0, double t, double *y,
                       double *dy)
{
    const double s = a * a - w2;
    double c_term, s_term; /* e^{-at} C(t), e^{-at} S(t) */
    if (s < 0.0) {
        const double b = sqrt(-s), decay = exp(-a * t);
        c_term = decay * cos(b * t);
        s_term = decay * sin(b * t) / b;
    } else if (s == 0.0) {
        const double decay = exp(-a * t);
        c_term = decay;
        s_term = decay * t;
    } else {
        const double g = sqrt(s);
        const double slow = exp((g - a) * t), fast = exp(-(g + a) * t);
        c_term = 0.5 * (slow + fast);
        s_term = 0.5 * (slow - fast) / g;
    }
    *y = y0 * c_term + (v0 + a * y0) * s_term;
    *dy = v0 * c_term - (a * v0 + w2 * y0) * s_term;
}

static double dot3(const double *a, const double *b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }

/* |p - (p . u) u| relative to |p|: how far p is from being along u. */
static double off_axis(const double *p, const double *u)
{
    const double along = dot3(p, u);
    double perp2 = 0.0;
    for (int d = 0; d < 3; ++d) {
        const double e = p[d] - along * u[d];
        perp2 += e * e;
    }
    return sqrt(perp2);
}

static sb_reference_form none(char *why, size_t why_size, const char *reason)
{
    if (why)
        snprintf(why, why_size, "%s", reason);
    return SB_FORM_NONE;
}

sb_reference_form sb_reference_detect(const sb_scene *s, sb_reference *ref, char *why,
                                      size_t why_size)
{
    memset(ref, 0, sizeof *ref);
    ref->scene = s;
    if (s->reference == SB_REFERENCE_NONE)
        return none(why, why_size, "turned off by the scene (reference.kind = none)");
    if (s->body_count > 0)
        return none(why, why_size, "rigid bodies: their closed forms are body_reference.h's");
    if (s->collider_count == 1 && s->colliders[0].type == SB_COLLIDER_PLANE && !s->contact.pairs &&
        s->spring_count == 0) {
        const sb_collider *plane = &s->colliders[0];
        if (s->drag > 0.0 || s->contact.friction > 0.0)
            return none(why, why_size, "bouncing with drag or friction has no closed form here");
        if (!(dot3(s->gravity, plane->normal) < 0.0))
            return none(why, why_size, "gravity does not pull towards the plane");
        for (size_t i = 0; i < s->particle_count; ++i) {
            const sb_particle *p = &s->particles[i];
            if (!p->fixed && dot3(plane->normal, p->x) - plane->offset < p->radius)
                return none(why, why_size, "a particle starts touching or inside the plane");
        }
        ref->form = SB_FORM_BOUNCING;
        return ref->form;
    }
    if (s->collider_count > 0 || s->contact.pairs)
        return none(why, why_size, "contacts have no closed form here");
    if (s->spring_count == 0) {
        ref->form = SB_FORM_BALLISTIC;
        return ref->form;
    }
    if (s->spring_count > 1 || s->particle_count != 2)
        return none(why, why_size, "more than one spring or more than two particles");
    const sb_spring *sp = &s->springs[0];
    const sb_particle *pa = &s->particles[sp->a], *pb = &s->particles[sp->b];
    if (pa->fixed == pb->fixed)
        return none(why, why_size, "the spring needs exactly one pinned end");
    ref->particle = pa->fixed ? sp->b : sp->a;
    ref->anchor = pa->fixed ? sp->a : sp->b;
    const sb_particle *p = &s->particles[ref->particle], *q = &s->particles[ref->anchor];
    const double m = p->mass;
    ref->omega2 = sp->k / m;

    /* Isotropic: zero rest length and no spring damping make the force
     * -k d - c_drag v linear, so each coordinate is its own oscillator. */
    if (sp->rest == 0.0 && sp->damping == 0.0) {
        ref->form = SB_FORM_OSCILLATOR_ISOTROPIC;
        ref->decay = s->drag / (2.0 * m);
        return ref->form;
    }
    if (sp->k == 0.0)
        return none(why, why_size, "a spring of zero stiffness with rest length or damping");

    /* Line: motion stays on the spring's line when v0 and g lie along it. */
    double d[3], len = 0.0;
    for (int k = 0; k < 3; ++k)
        d[k] = p->x[k] - q->x[k];
    len = sqrt(dot3(d, d));
    if (!(len > 0.0))
        return none(why, why_size, "the particle starts on its anchor");
    for (int k = 0; k < 3; ++k)
        ref->axis[k] = d[k] / len;
    /* Off-axis components up to 1e-12 of their size are round-off in the
     * scene file, not motion that would leave the line. */
    const double tiny = 1e-12;
    if (off_axis(p->v, ref->axis) > tiny * (sqrt(dot3(p->v, p->v)) + 1e-300))
        return none(why, why_size, "the initial velocity is not along the spring");
    if (off_axis(s->gravity, ref->axis) > tiny * (sqrt(dot3(s->gravity, s->gravity)) + 1e-300))
        return none(why, why_size, "gravity is not along the spring");
    ref->decay = (sp->damping + s->drag) / (2.0 * m);
    ref->equilibrium = sp->rest + dot3(s->gravity, ref->axis) / ref->omega2;
    if (sp->rest > 0.0) {
        /* The 1-D law holds while the distance stays > 0. Energy
         * E = v^2/2 + w^2 y^2/2 never grows, so |y| <= sqrt(y0^2 + v0^2/w^2). */
        const double y0 = len - ref->equilibrium, v0 = dot3(p->v, ref->axis);
        const double amplitude = sqrt(y0 * y0 + v0 * v0 / ref->omega2);
        if (!(ref->equilibrium - amplitude > 0.0))
            return none(why, why_size, "the particle could reach its anchor");
    }
    ref->form = SB_FORM_OSCILLATOR_LINE;
    return ref->form;
}

void sb_reference_eval(const sb_reference *ref, double t, double *x, double *v)
{
    const sb_scene *s = ref->scene;
    const size_t dim = (size_t)s->dim;
    for (size_t i = 0; i < s->particle_count; ++i) {
        const sb_particle *p = &s->particles[i];
        for (size_t d = 0; d < dim; ++d) {
            x[i * dim + d] = p->x[d];
            v[i * dim + d] = 0.0;
        }
    }
    if (ref->form == SB_FORM_BALLISTIC) {
        for (size_t i = 0; i < s->particle_count; ++i) {
            const sb_particle *p = &s->particles[i];
            if (p->fixed)
                continue;
            const double z = -(s->drag / p->mass) * t;
            const double e = exp(z), f1 = phi1(z), f2 = phi2(z);
            for (size_t d = 0; d < dim; ++d) {
                x[i * dim + d] = p->x[d] + p->v[d] * t * f1 + s->gravity[d] * t * t * f2;
                v[i * dim + d] = p->v[d] * e + s->gravity[d] * t * f1;
            }
        }
    } else if (ref->form == SB_FORM_BOUNCING) {
        const sb_collider *plane = &s->colliders[0];
        const double *n = plane->normal;
        const double an = dot3(s->gravity, n); /* < 0 */
        const double e = s->contact.restitution;
        for (size_t i = 0; i < s->particle_count; ++i) {
            const sb_particle *p = &s->particles[i];
            if (p->fixed)
                continue;
            /* normal coordinate q (height of the contact point), its speed u */
            double q = dot3(n, p->x) - plane->offset - p->radius, u = dot3(n, p->v), left = t;
            for (int bounce = 0; bounce < 100000; ++bounce) {
                /* time to reach q = 0: q + u s + an s^2 / 2 = 0, the positive root */
                const double to_impact = (-u - sqrt(u * u - 2.0 * an * q)) / an;
                if (left <= to_impact) {
                    q += u * left + 0.5 * an * left * left;
                    u += an * left;
                    left = 0.0;
                    break;
                }
                left -= to_impact;
                u = -e * (u + an * to_impact);
                q = 0.0;
                if (u <= 1e-12 * sqrt(-2.0 * an * 1.0)) { /* at rest: the geometric series of bounces is spent */
                    u = 0.0;
                    break;
                }
            }
            const double q0 = dot3(n, p->x) - plane->offset - p->radius, u0 = dot3(n, p->v);
            for (size_t d = 0; d < dim; ++d) {
                /* tangential: ballistic; normal: the bouncing coordinate */
                const double gt = s->gravity[d] - an * n[d], vt = p->v[d] - u0 * n[d];
                x[i * dim + d] = p->x[d] + vt * t + 0.5 * gt * t * t + (q - q0) * n[d];
                v[i * dim + d] = vt + gt * t + u * n[d];
            }
        }
    } else if (ref->form == SB_FORM_OSCILLATOR_ISOTROPIC) {
        const sb_particle *p = &s->particles[ref->particle], *q = &s->particles[ref->anchor];
        for (size_t d = 0; d < dim; ++d) {
            const double eq = q->x[d] + s->gravity[d] / ref->omega2;
            double y, dy;
            oscillator(ref->decay, ref->omega2, p->x[d] - eq, p->v[d], t, &y, &dy);
            x[ref->particle * dim + d] = eq + y;
            v[ref->particle * dim + d] = dy;
        }
    } else if (ref->form == SB_FORM_OSCILLATOR_LINE) {
        const sb_particle *p = &s->particles[ref->particle], *q = &s->particles[ref->anchor];
        double len = 0.0;
        for (int d = 0; d < 3; ++d)
            len += (p->x[d] - q->x[d]) * (p->x[d] - q->x[d]);
        len = sqrt(len);
        double y, dy;
        oscillator(ref->decay, ref->omega2, len - ref->equilibrium, dot3(p->v, ref->axis), t, &y,
                   &dy);
        for (size_t d = 0; d < dim; ++d) {
            x[ref->particle * dim + d] = q->x[d] + (ref->equilibrium + y) * ref->axis[d];
            v[ref->particle * dim + d] = dy * ref->axis[d];
        }
    }
}

const char *sb_reference_describe(const sb_reference *ref)
{
    const int drag = ref->scene && ref->scene->drag > 0.0;
    switch (ref->form) {
    case SB_FORM_BALLISTIC: return drag ? "closed form: ballistic with linear drag" : "closed form: ballistic";
    case SB_FORM_OSCILLATOR_LINE: return "closed form: damped oscillator along the spring";
    case SB_FORM_OSCILLATOR_ISOTROPIC: return "closed form: isotropic oscillator (zero rest length)";
    case SB_FORM_BOUNCING: return "closed form: bouncing on a plane with restitution";
    case SB_FORM_NONE: break;
    }
    return "none";
}

double sb_scene_energy(const sb_scene *s, const double *x, const double *v)
{
    const size_t dim = (size_t)s->dim;
    double e = 0.0;
    for (size_t i = 0; i < s->particle_count; ++i) {
        const sb_particle *p = &s->particles[i];
        if (p->fixed)
            continue;
        double v2 = 0.0, gx = 0.0;
        for (size_t d = 0; d < dim; ++d) {
            v2 += v[i * dim + d] * v[i * dim + d];
            gx += s->gravity[d] * x[i * dim + d];
        }
        e += 0.5 * p->mass * v2 - p->mass * gx;
    }
    for (size_t k = 0; k < s->spring_count; ++k) {
        const sb_spring *sp = &s->springs[k];
        e += sb_spring_energy(sp, s->dim, x + sp->a * dim, x + sp->b * dim);
    }
    return e;
}

int sb_scene_conserves_energy(const sb_scene *s)
{
    if (s->drag > 0.0 || s->collider_count > 0 || s->contact.pairs)
        return 0;
    for (size_t k = 0; k < s->spring_count; ++k)
        if (s->springs[k].damping > 0.0)
            return 0;
    return 1;
}
