/* Closed forms of rigid bodies in contact: one sphere on one plane
 * (rolling, or sliding to rolling), one box on a slope (sliding or held)
 * and Newton's cradle (contact_reference.c;
 * internal to body_reference.c). */
#ifndef STEPBENCH_CONTACT_REFERENCE_H
#define STEPBENCH_CONTACT_REFERENCE_H

#include <stddef.h>

#include "stepbench/body_reference.h"

/* 1 when the scene is the form (ref filled), else 0 with why. */
int sb_contact_reference_sphere_on_plane(const sb_scene *scene, sb_body_reference *ref, char *why, size_t why_size);
int sb_contact_reference_box_on_plane(const sb_scene *scene, sb_body_reference *ref, char *why, size_t why_size);
int sb_contact_reference_cradle(const sb_scene *scene, sb_body_reference *ref, char *why, size_t why_size);
/* Every body's state at t (ref->form one of the three). */
void sb_contact_reference_eval(const sb_body_reference *ref, double t, sb_body_state *out);

#endif
