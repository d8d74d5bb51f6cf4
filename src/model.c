/* Model defaults, mass properties and the mechanism's derived geometry (core layer: the
 * meshes are loaded by model_meshes.c, io layer). */
#include "model.h"

#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vec3.h"

/* where each law's params live in MuscleDef, generated from the one list */
#define MODEL_LAW_OFFSET_(E, n, f, P, S, c) [E] = offsetof(MuscleDef, f),
static const size_t law_params_offset[MUSCLE_LAW_COUNT] = {MUSCLE_LAW_LIST(MODEL_LAW_OFFSET_)};
#undef MODEL_LAW_OFFSET_

const void *model_law_params(const MuscleDef *md, int law) {
    return law >= 0 && law < MUSCLE_LAW_COUNT ? (const char *)md + law_params_offset[law] : NULL;
}

void *model_law_params_mut(MuscleDef *md, int law) {
    return law >= 0 && law < MUSCLE_LAW_COUNT ? (char *)md + law_params_offset[law] : NULL;
}


const char *coordinate_name(Coordinate c) {
    return (int)c >= 0 && (int)c < COORDINATE_COUNT ? coordinate_names[c] : "?";
}

int model_enum_index(const char *const *names, int n, const char *name) {
    for (int i = 0; i < n; i++)
        if (!strcmp(names[i], name)) return i;
    return -1;
}

const char *model_camera_problem(const RenderDef *r, const char **key) {
    double d[3], c[3];
    v3_sub(d, r->target, r->eye);
    *key = "eye";
    if (v3_norm(d) < 1e-6) return "the camera eye and target must differ";
    *key = "up";
    double un = v3_norm(r->up);
    if (un < 1e-12) return "the camera up vector must not be zero";
    v3_cross(c, d, r->up);
    if (v3_norm(c) < 1e-6 * v3_norm(d) * un)
        return "the camera up vector must not be parallel to the view direction (target - eye)";
    return NULL;
}

/* anatomical landmarks a body may name (README "Your own bones"); the shipped meshes' values
 * are in meshes/landmarks.txt */
const char *const landmark_names[] = {
    "trochlea_centre", "capitulum_centre", "medial_epicondyle", "lateral_epicondyle", "humeral_head_centre",
    "lesser_tubercle",
    "olecranon_tip", "coronoid_tip", "trochlear_notch_centre", "radial_notch_centre", "ulnar_head_centre",
    "ulnar_styloid_tip",
    "radial_head_centre", "radial_tuberosity", "ulnar_notch_centre", "distal_radius_centre", "radial_styloid_tip", NULL};
const char *const landmark_bones[] = {
    "humerus", "humerus", "humerus", "humerus", "humerus", "humerus",
    "ulna", "ulna", "ulna", "ulna", "ulna", "ulna",
    "radius", "radius", "radius", "radius", "radius", NULL};

int model_landmark_index(const char *name) {
    for (int i = 0; landmark_names[i]; i++)
        if (!strcmp(landmark_names[i], name)) return i;
    return -1;
}

int model_find_body(const ElbowModel *m, const char *name) {
    for (int i = 0; i < m->nbodies; i++)
        if (strcmp(m->bodies[i].name, name) == 0) return i;
    return -1;
}

void model_free(ElbowModel *m) {
    for (int i = 0; i < ELBOW_MAX_BODIES; i++) {
        mesh_free(&m->meshes[i]);
        mesh_free(&m->hulls[i]);
    }
    for (int i = 0; i < m->nloads; i++) {
        free(m->loads[i].table);
        m->loads[i].table = NULL;
    }
    for (int i = 0; i < m->nstimuli; i++) free(m->stimuli[i].table);
    free(m->muscles);
    free(m->neurons);
    free(m->stimuli);
    m->muscles = NULL;
    m->neurons = NULL;
    m->stimuli = NULL;
    m->nmuscles = m->nneurons = m->nstimuli = 0;
    for (int i = 0; i < m->sweep.nkeys; i++) {
        SweepKeyDef *k = &m->sweep.keys[i];
        free(k->values);
        free(k->value_line);
        free(k->value_col);
        k->values = NULL;
        k->value_line = k->value_col = NULL;
        k->nvalues = 0;
    }
    m->sweep.nkeys = 0;
}

int model_find_muscle(const ElbowModel *m, const char *name) {
    for (int i = 0; i < m->nmuscles; i++)
        if (strcmp(m->muscles[i].name, name) == 0) return i;
    return -1;
}

static void model_warn(ElbowModel *m, const char *fmt, const char *a, double v)
    __attribute__((format(printf, 2, 0)));
static void model_warn(ElbowModel *m, const char *fmt, const char *a, double v) {
    if (m->nwarnings >= ELBOW_MAX_WARNINGS) return;
    snprintf(m->warnings[m->nwarnings++], sizeof m->warnings[0], fmt, a, v);
}

void model_add_warning(ElbowModel *m, const char *fmt, ...) {
    if (m->nwarnings >= ELBOW_MAX_WARNINGS) return;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(m->warnings[m->nwarnings++], sizeof m->warnings[0], fmt, ap);
    va_end(ap);
}

/* distance of point p from the line through a along unit u */
static double line_distance(const double p[3], const double a[3], const double u[3]) {
    double d[3], c[3];
    v3_sub(d, p, a);
    v3_cross(c, d, u);
    return v3_norm(c);
}

static int check_geometry(ElbowModel *m, ElbowError *err) {
    ElbowDef *d = &m->elbow;
    double tc = v3_dist(d->trochlea, d->capitulum);
    if (tc < 0.002)
        return elbow_fail(err, ELBOW_EXIT_GEOMETRY,
                          "%s: model.elbow: trochlea and capitulum are %.2g mm apart; the flexion "
                          "axis runs through both centres, so they must be at least 2 mm apart",
                          m->scene_path, tc * 1e3);
    v3_sub(m->flexion_axis, d->capitulum, d->trochlea);
    v3_normalize(m->flexion_axis);
    double cu = v3_dist(d->capitulum, d->druj);
    if (cu < 0.02)
        return elbow_fail(err, ELBOW_EXIT_GEOMETRY,
                          "%s: model.elbow: capitulum and druj are %.3g m apart; the radius pivots "
                          "about the line between them, which needs a forearm-length separation",
                          m->scene_path, cu);
    v3_sub(m->pronation_axis, d->capitulum, d->druj);
    v3_normalize(m->pronation_axis);
    double off = line_distance(d->druj, d->trochlea, m->flexion_axis);
    if (off < 0.02)
        return elbow_fail(err, ELBOW_EXIT_GEOMETRY,
                          "%s: model.elbow: the distal radioulnar joint lies %.3g m from the "
                          "flexion axis (trochlea->capitulum); it must sit down the forearm, or "
                          "flexion and the forearm linkage become singular",
                          m->scene_path, off);
    /* the ulna's long axis (trochlea -> druj) must not be parallel to the flexion axis;
     * its component perpendicular to the flexion axis is the axis eq. (6) holds still */
    double tu[3];
    v3_sub(tu, d->druj, d->trochlea);
    double along = fabs(v3_dot(tu, m->flexion_axis)) / v3_norm(tu);
    if (along > 0.9)
        return elbow_fail(err, ELBOW_EXIT_GEOMETRY,
                          "%s: model.elbow: the ulna's long axis (trochlea->druj) is within %.0f deg "
                          "of the flexion axis; the forearm must hang across the axis",
                          m->scene_path, RAD2DEG(acos(along)));
    return 0;
}

/* the reference-frame directions the coordinates are measured in, and the middle pose of the
 * limits */
static void derive_joint_frames(ElbowModel *m) {
    const ElbowDef *d = &m->elbow;
    double tu[3];
    v3_sub(tu, d->druj, d->trochlea);
    v3_madd(m->ulna_axis, tu, m->flexion_axis, -v3_dot(tu, m->flexion_axis));
    v3_normalize(m->ulna_axis);
    v3_madd(m->radius_ref_dir, m->flexion_axis, m->pronation_axis,
            -v3_dot(m->flexion_axis, m->pronation_axis));
    v3_normalize(m->radius_ref_dir);
    /* ODE measures a joint angle in (-180, 180] deg from the pose the joint was made in, so a
     * stop at or near +-180 deg from that pose is hit from the wrong side once the angle wraps
     * (a flexion stop at 180 deg made the forearm explode). The joints are therefore made at
     * the middle of each coordinate's limits: the ODE angle is q - mid, the stops are at
     * (lo - mid, hi - mid), and the wrap lies (360 - (hi - lo))/2 deg beyond each stop (scene.c
     * keeps that at least 5 deg, or the range a full turn, which ODE treats as no stop) */
    const ExperimentDef *x = &m->experiment;
    double flo = d->flexion_min, fhi = d->flexion_max;
    double plo = d->pronation_min, phi = d->pronation_max;
    if (x->lock_flexion) flo = fhi = x->lock_flexion_value;
    if (x->lock_pronation) plo = phi = x->lock_pronation_value;
    m->flexion_mid = 0.5 * (flo + fhi);
    m->pronation_mid = 0.5 * (plo + phi);
}

/* moment of inertia [kg m^2] of p about the line through o along unit u */
static double axis_inertia(const MassProps *p, const double o[3], const double u[3]) {
    const double *I = p->inertia; /* Ixx Iyy Izz Ixy Ixz Iyz, tensor entries */
    double Iu[3] = {I[0] * u[0] + I[3] * u[1] + I[4] * u[2], I[3] * u[0] + I[1] * u[1] + I[5] * u[2],
                    I[4] * u[0] + I[5] * u[1] + I[2] * u[2]};
    double r[3];
    v3_sub(r, p->com, o);
    double along = v3_dot(r, u);
    return v3_dot(u, Iu) + p->mass * (v3_dot(r, r) - along * along);
}

/* The joint damping torque -c qdot is applied explicitly (from the rate at the start of the
 * step), so with the inertia I about the axis a step multiplies the rate by 1 - dt c / I. That
 * alone diverges at dt c / I = 2; above 1 the rate overshoots zero every step, and with both
 * coordinates moving (the forearm's inertia about the flexion axis changes with pronation) it
 * was measured to diverge already at 0.9 x 2: refused above 1. */
static int check_damping(ElbowModel *m, ElbowError *err) {
    const ElbowDef *d = &m->elbow;
    const double dt = m->experiment.timestep;
    const double c[2] = {d->flexion_damping, d->pronation_damping};
    const double I[2] = {m->flexion_inertia, m->pronation_inertia};
    static const char *const key[2] = {"flexion_damping", "pronation_damping"};
    for (int k = 0; k < 2; k++) {
        if (!(c[k] > 0.0) || !(I[k] > 0.0)) continue;
        double f = dt * c[k] / I[k];
        if (f > 1.0)
            return elbow_fail(err, ELBOW_EXIT_SCENE,
                              "%s: model.elbow.%s: %.6g N m s/rad is too much for the explicit damping step: "
                              "experiment.timestep x damping / inertia = %.6g x %.6g / %.4g kg m^2 = %.4g > 1 "
                              "(the rate would overshoot zero every step and can diverge); use damping <= %.4g "
                              "N m s/rad or experiment.timestep <= %.3g s",
                              d->damping_where[k][0] ? d->damping_where[k] : m->scene_path, key[k], c[k], dt, c[k],
                              I[k], f, I[k] / dt, I[k] / c[k]);
    }
    return 0;
}

/* every body is one of the three bones or welded (directly or in a chain) to one: a free
 * body would fall without end and fault the run seconds later */
static int check_attached(const ElbowModel *m, ElbowError *err) {
    const ElbowDef *d = &m->elbow;
    for (int i = 0; i < m->nbodies; i++) {
        int r = model_body_root(m, i);
        if (r == d->humerus || r == d->ulna || r == d->radius) continue;
        return elbow_fail(err, ELBOW_EXIT_SCENE,
                          "%s: model.bodies.%s: no joint or weld attaches this body (the joints hold "
                          "humerus '%s', ulna '%s' and radius '%s'), so it would fall freely; weld it to one "
                          "of them (weld_to: %s) or remove it",
                          m->bodies[i].where[0] ? m->bodies[i].where : m->scene_path, m->bodies[i].name,
                          m->bodies[d->humerus].name, m->bodies[d->ulna].name, m->bodies[d->radius].name,
                          m->bodies[d->radius].name);
    }
    return 0;
}

static int body_mass(ElbowModel *m, int i, ElbowError *err) {
    BodyDef *b = &m->bodies[i];
    char msg[1024] = "";
    MassProps *p = &m->own_mass[i];
    const Mesh *mm = b->mass_from == MASS_MESH_HULL ? &m->hulls[i] : &m->meshes[i];
    switch (b->mass_source) {
    case MASS_EXPLICIT:
        p->mass = b->mass;
        v3_copy(p->com, b->com);
        memcpy(p->inertia, b->inertia, sizeof p->inertia);
        {
            double pm[3];
            massprops_principal(p, pm);
            int bad = !(pm[0] > 0 && pm[1] > 0 && pm[2] > 0);
            for (int k = 0; k < 3 && !bad; k++)
                if (pm[k] > pm[(k + 1) % 3] + pm[(k + 2) % 3] + 1e-12 * (pm[0] + pm[1] + pm[2])) bad = 1;
            if (bad)
                return elbow_fail(err, ELBOW_EXIT_SCENE,
                                  "%s: model.bodies.%s.inertia: not a physical inertia tensor "
                                  "(principal moments %.3g %.3g %.3g kg m^2 must be positive and "
                                  "satisfy the triangle inequality)",
                                  m->scene_path, b->name, pm[0], pm[1], pm[2]);
        }
        return 0;
    case MASS_FROM_DENSITY:
        if (massprops_from_mesh(mm, b->density, p, msg, sizeof msg))
            return elbow_fail(err, ELBOW_EXIT_MESH, "%s: body '%s' (mesh %s): %s", m->scene_path,
                              b->name, b->mesh_path, msg);
        return 0;
    case MASS_FROM_MESH_SCALED:
        if (massprops_from_mesh_mass(mm, b->mass, p, msg, sizeof msg))
            return elbow_fail(err, ELBOW_EXIT_MESH, "%s: body '%s' (mesh %s): %s", m->scene_path,
                              b->name, b->mesh_path, msg);
        return 0;
    }
    return 0;
}

int model_derive(ElbowModel *m, ElbowError *err) {
    for (int i = 0; i < m->nbodies; i++) {
        if (body_mass(m, i, err)) return err->code;
        if (m->own_mass[i].mass > 20.0 && i != m->elbow.humerus)
            model_warn(m, "body '%s': mass %.3g kg is implausible for a forearm bone (expected "
                          "well under 2 kg); check density, mass and mesh scale",
                       m->bodies[i].name, m->own_mass[i].mass);
    }
    /* welded bodies add their mass to the root of their weld chain */
    for (int i = 0; i < m->nbodies; i++) m->mass[i] = m->own_mass[i];
    for (int i = 0; i < m->nbodies; i++) {
        if (m->bodies[i].weld_to < 0) continue;
        int r = i;
        while (m->bodies[r].weld_to >= 0) r = m->bodies[r].weld_to;
        massprops_add(&m->mass[r], &m->own_mass[i]);
        memset(&m->mass[i], 0, sizeof m->mass[i]);
    }
    if (check_geometry(m, err)) return err->code;
    if (check_attached(m, err)) return err->code;
    derive_joint_frames(m);
    /* inertias about the two axes, for the damping step's stability */
    const ElbowDef *d = &m->elbow;
    m->flexion_inertia = m->pronation_inertia = 0.0;
    for (int i = 0; i < m->nbodies; i++) {
        int r = model_body_root(m, i);
        if (i != r || (r != d->ulna && r != d->radius)) continue;
        m->flexion_inertia += axis_inertia(&m->mass[r], d->trochlea, m->flexion_axis);
        if (r == d->radius) m->pronation_inertia = axis_inertia(&m->mass[r], d->capitulum, m->pronation_axis);
    }
    return check_damping(m, err);
}

/* model_body_root: inline in model.h (the path stage asks it for every point of every step) */
