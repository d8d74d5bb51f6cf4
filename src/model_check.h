/* model_check: geometry a model can be checked against once its meshes are loaded, and the
 * muscle-tendon lengths at a pose (core layer: pure, no ODE).
 *
 * All checks read the reference pose (the meshes as drawn: flexion 0, pronation =
 * mesh_pronation), where every point, wrap surface and joint centre is given. Each finding is a
 * warning (model_add_warning) naming the muscle, body and distance; model.checks sets the
 * thresholds. Run by model_finalize after the mass properties, so `check` and every run print
 * them before step 1. */
#ifndef ELBOW_MODEL_CHECK_H
#define ELBOW_MODEL_CHECK_H

#include "mesh.h"
#include "model.h"

/* exact distance [m] from p to the triangle (a, b, c) (closest point by Voronoi regions);
 * closest, if not NULL, receives that point */
double check_point_triangle_distance(const double p[3], const double a[3], const double b[3], const double c[3],
                                     double closest[3]);
/* distance [m] from p to the surface of a mesh (every triangle; HUGE_VAL for an empty mesh) */
double check_point_mesh_distance(const double p[3], const Mesh *m);
/* gap [m] between a wrap surface and a mesh: 0 when the surface meets the mesh (some triangle
 * has points both nearer to and farther from the axis/centre than the radius), else the
 * smallest distance between them. A cylinder counts within +-(3 radius + 20 mm) of its centre
 * along the axis. */
double check_wrap_mesh_gap(const WrapDef *w, const Mesh *m);
/* the radius's pronation as the meshes show it [rad]: the direction of the distal radius's
 * centroid (its vertices in the distal fifth along the pronation axis) about the pronation
 * axis, 0 = anterior (neutral), -90 deg = lateral (supinated), +90 = medial (prone). Returns
 * 0 and the angle, or -1 without a radius mesh. */
int check_mesh_pronation(const ElbowModel *m, double *pronation);

/* muscle-tendon lengths of muscle i at a pose */
typedef struct {
    double path_length;     /* [m] the musculotendon path (origin to insertion, wraps included) */
    int has_fiber;          /* 0: the law has no fibre or tendon (linear-hill); the rest is 0 */
    double fiber_length;    /* [m] */
    double tendon_length;   /* [m] (rigid tendon: its slack length while taut) */
    double fiber_length_norm; /* fibre / optimal fibre length */
    double passive_force;   /* [N] passive tension along the path there */
    double max_force;       /* [N] F0 (the law's full-width force) */
} MuscleLengths;

/* the lengths of every muscle at (flexion, pronation) [rad] into out[nmuscles]; 0, or an
 * ELBOW_EXIT_SCENE with err when a path has zero length */
int check_muscle_lengths(const ElbowModel *m, double flexion, double pronation, MuscleLengths *out, ElbowError *err);
/* fits each `tendon_slack_length: auto` (muscle i's law block) so that the fibre is at its
 * optimal length at the muscle's slack_pose_deg: lts = L - lopt cos(alpha0) (passive fibre,
 * tendon at slack, the usual practice); the fitted number replaces the placeholder, so the
 * resolved scene records it. 0, or ELBOW_EXIT_SCENE when the path there is shorter than the
 * fibre. */
int check_fit_tendon_slack(ElbowModel *m, ElbowError *err);
/* every misplacement warning of the model (muscle points, wraps, joint centres, the mesh
 * pronation, forces at the initial pose) into m->warnings; returns the number added */
int check_model_placement(ElbowModel *m);

#endif
