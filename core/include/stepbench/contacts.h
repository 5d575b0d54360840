/* stepbench — collision response in the core: static implicit-surface
 * colliders with back-up or projection, and sphere-sphere impulses.
 *
 * The response wraps any stepper: it is given a function that advances
 * the whole system by some h, and decides how to split each step around
 * the contacts it finds. */
#ifndef STEPBENCH_CONTACTS_H
#define STEPBENCH_CONTACTS_H

#include <stddef.h>

#include "stepbench/scene.h"

#ifdef __cplusplus
extern "C" {
#endif

/// Advances the whole state (x, v in place) from t by h; 0 on success.
typedef int (*sb_advance_fn)(void *context, double *x, double *v, double t, double h);

typedef struct sb_contact_counters {
    unsigned long long backups;         ///< steps split at a contact time (backup mode)
    unsigned long long projections;     ///< particles moved out of a collider
    unsigned long long bounces;         ///< velocity responses at static colliders
    unsigned long long pair_impulses;   ///< sphere-sphere impulses
    unsigned long long capped_steps;    ///< steps that hit the back-up cap and projected the rest
    unsigned long long tree_rebuilds;   ///< sphere-pair tree builds (first, and when refits degraded it)
} sb_contact_counters;

typedef struct sb_contacts sb_contacts;

/// NULL when out of memory. The scene is borrowed.
sb_contacts *sb_contacts_create(const sb_scene *scene);
void sb_contacts_destroy(sb_contacts *contacts);
const sb_contact_counters *sb_contacts_counters(const sb_contacts *contacts);

/// One step of h with collision response; returns advance()'s error.
int sb_contacts_step(sb_contacts *contacts, sb_advance_fn advance, void *context, double *x, double *v,
                     double t, double h);

/// The velocity response at a surface with unit normal n (dim numbers):
/// if v moves into it, v <- v_t - e v_n, and friction takes at most
/// mu (1 + e) |v_n| off v_t (Coulomb, the tangential impulse bounded by mu
/// times the normal one). Returns 1 when v changed.
int sb_contact_respond(double *v, const double *n, int dim, double restitution, double friction);

#ifdef __cplusplus
}
#endif

#endif
