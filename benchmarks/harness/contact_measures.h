/* What the harness judges on bodies in contact, from the states an engine
 * reads back: whether a stack stands, how far a body held by friction has
 * crept, how a lone body slid, and what is left moving at the end. */
#ifndef STEPBENCH_CONTACT_MEASURES_H
#define STEPBENCH_CONTACT_MEASURES_H

#include "stepbench/plugin.h"

/* A body's size for the judgement: its smallest half extent (a box: its
 * smallest half side; a sphere or capsule: its radius), m. */
double sb_body_size(const sb_body *body);

/* Whether the scene's bodies still stand where they started: every body's
 * centre within its size (above) of its start. A box that tips over or
 * slides off the one below moves by at least that much; contact slop that
 * lets a stack settle (Box2D's 5 mm a contact, ten deep) does not; a
 * NaN position falls. With the largest displacement and whose it is. */
typedef struct sb_stand_judgement {
    int stands;     /* 1: every body within its size of its start */
    double drift;   /* the largest centre displacement, m */
    size_t which;   /* the body that moved most */
} sb_stand_judgement;
sb_stand_judgement sb_bodies_stand(const sb_scene *scene, const sb_body_state *start, const sb_body_state *now);

/* Creep of a body friction should hold: the distance its centre has moved
 * along the plane (m) and its speed (m/s) at `now`. */
typedef struct sb_creep {
    double distance;  /* m, |x - x0| with the normal part removed */
    double speed;     /* m/s */
} sb_creep;
sb_creep sb_body_creep(const double normal[3], const sb_body_state *start, const sb_body_state *now);

/* The harness's contact figures of a run's last read-back at time t, for
 * a body scene with colliders or body pairs (sb_scene_has_body_contacts):
 * the stands / falls judgement against the scene's start; for a lone body
 * on a plane (has_creep) its travel along the plane, the constant
 * acceleration that travel means from rest (2 d / t^2) and the angle
 * between its path and the fall line (a pyramid friction model bends a
 * slide that runs across its axes); the fastest body's speed and the
 * bodies' kinetic energy at the end (a stack at rest should have neither:
 * what is left is jitter); and the end velocities of a few bodies (a
 * cradle's outgoing balls). */
#define SB_CONTACT_END_BODIES 10
typedef struct sb_contact_outcome {
    sb_stand_judgement stand;
    int has_creep;             /* one body on one plane */
    sb_creep creep;
    double slide_acceleration; /* m/s^2: 2 creep / t^2 (has_creep) */
    double reference_acceleration; /* m/s^2: the closed form's, a slide or a roll from rest at one
                                      acceleration throughout (simulate.c sets it); NaN when none */
    double path_angle;         /* rad: the path from the start against the fall line (has_creep; NaN when it
                                  did not move or the plane is level) */
    double end_speed;          /* m/s: the fastest centre */
    double end_kinetic;        /* J: translation and rotation */
    size_t end_count;          /* bodies whose end velocity is kept: all of them up to SB_CONTACT_END_BODIES */
    double end_v[SB_CONTACT_END_BODIES][3];
} sb_contact_outcome;
int sb_scene_has_body_contacts(const sb_scene *scene);
sb_contact_outcome sb_contact_outcome_of(const sb_scene *scene, const sb_body_state *now, double t);

#endif
