/* What the harness judges on bodies in contact, from the states an engine
 * reads back: whether a stack stands, and how far a body held by friction
 * has crept. */
#ifndef STEPBENCH_CONTACT_MEASURES_H
#define STEPBENCH_CONTACT_MEASURES_H

#include "stepbench/plugin.h"

/* A body's size for the judgement: its smallest half extent (a box: its
 * smallest half side; a sphere or capsule: its radius), m. */
double sb_body_size(const sb_body *body);

/* Whether the scene's bodies still stand where they started: every body's
 * centre within its size (above) of its start. A box that tips over or
 * slides off the one below moves by at least that much; contact slop that
 * lets a stack settle (Box2D's 5 mm a contact, ten deep) does not.
 * `drift` (may be NULL): the largest displacement of any body, m, and
 * `which` (may be NULL) that body's index. */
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

#endif
