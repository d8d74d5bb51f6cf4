/* model_check: misplacement checks against the loaded meshes, muscle-tendon lengths at a pose
 * and tendon slack fitting (see model_check.h). Geometry is exact where it is cheap: point to
 * triangle by Voronoi regions (Ericson, Real-Time Collision Detection, 2005, sec. 5.1.5),
 * wrap surface to triangle by the triangle's nearest and farthest distance to the axis or
 * centre. Meshes of a few thousand triangles take microseconds per point. */
#include "model_check.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "kinematics.h"
#include "muscle_state.h"
#include "path.h"
#include "vec3.h"

double check_point_triangle_distance(const double p[3], const double a[3], const double b[3], const double c[3],
                                     double closest[3]) {
    double ab[3], ac[3], ap[3], q[3];
    v3_sub(ab, b, a);
    v3_sub(ac, c, a);
    v3_sub(ap, p, a);
    double d1 = v3_dot(ab, ap), d2 = v3_dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) { /* vertex region a */
        v3_copy(q, a);
        goto done;
    }
    double bp[3];
    v3_sub(bp, p, b);
    double d3 = v3_dot(ab, bp), d4 = v3_dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) { /* vertex region b */
        v3_copy(q, b);
        goto done;
    }
    double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) { /* edge ab */
        v3_madd(q, a, ab, d1 / (d1 - d3));
        goto done;
    }
    double cp[3];
    v3_sub(cp, p, c);
    double d5 = v3_dot(ab, cp), d6 = v3_dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) { /* vertex region c */
        v3_copy(q, c);
        goto done;
    }
    double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) { /* edge ac */
        v3_madd(q, a, ac, d2 / (d2 - d6));
        goto done;
    }
    double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) { /* edge bc */
        double bc[3];
        v3_sub(bc, c, b);
        v3_madd(q, b, bc, (d4 - d3) / ((d4 - d3) + (d5 - d6)));
        goto done;
    }
    { /* inside the face */
        double den = va + vb + vc;
        if (!(fabs(den) > 0)) { /* degenerate triangle: the nearest of its vertices */
            double da = v3_dist(p, a), db = v3_dist(p, b), dc = v3_dist(p, c);
            v3_copy(q, da <= db && da <= dc ? a : db <= dc ? b : c);
            goto done;
        }
        double v = vb / den, w = vc / den;
        for (int k = 0; k < 3; k++) q[k] = a[k] + ab[k] * v + ac[k] * w;
    }
done:
    if (closest) v3_copy(closest, q);
    return v3_dist(p, q);
}

static const double *vtx(const Mesh *m, int t, int k) { return &m->vertices[3 * (size_t)m->indices[3 * (size_t)t + (size_t)k]]; }

double check_point_mesh_distance(const double p[3], const Mesh *m) {
    double best = HUGE_VAL;
    if (!m || !m->vertices || !m->indices) return best;
    for (int t = 0; t < m->ntriangles; t++) {
        double d = check_point_triangle_distance(p, vtx(m, t, 0), vtx(m, t, 1), vtx(m, t, 2), NULL);
        if (d < best) best = d;
    }
    return best;
}

/* distance from the origin to the 2-D segment a-b */
static double seg2_origin(const double a[2], const double b[2]) {
    double d[2] = {b[0] - a[0], b[1] - a[1]};
    double l2 = d[0] * d[0] + d[1] * d[1];
    double s = l2 > 0 ? -(a[0] * d[0] + a[1] * d[1]) / l2 : 0.0;
    s = s < 0 ? 0 : s > 1 ? 1 : s;
    return hypot(a[0] + s * d[0], a[1] + s * d[1]);
}

double check_wrap_mesh_gap(const WrapDef *w, const Mesh *m) {
    double gap = HUGE_VAL;
    if (!m || !m->vertices || !m->indices) return gap;
    double u[3];
    v3_copy(u, w->axis);
    if (v3_normalize(u) == 0.0) return gap;
    double e1[3], e2[3], t[3] = {1, 0, 0};
    if (fabs(u[0]) > 0.9) v3_set(t, 0, 1, 0);
    v3_cross(e1, u, t);
    v3_normalize(e1);
    v3_cross(e2, u, e1);
    double reach = 3.0 * w->radius + 0.020; /* [m] the part of a cylinder the check considers */
    for (int tr = 0; tr < m->ntriangles; tr++) {
        const double *p[3] = {vtx(m, tr, 0), vtx(m, tr, 1), vtx(m, tr, 2)};
        double dmin, dmax = 0;
        if (w->kind == WRAP_SPHERE) {
            dmin = check_point_triangle_distance(w->center, p[0], p[1], p[2], NULL);
            for (int k = 0; k < 3; k++) dmax = fmax(dmax, v3_dist(p[k], w->center));
        } else {
            double q[3][2];
            int near = 0;
            for (int k = 0; k < 3; k++) {
                double r[3];
                v3_sub(r, p[k], w->center);
                if (fabs(v3_dot(r, u)) <= reach) near = 1;
                q[k][0] = v3_dot(r, e1);
                q[k][1] = v3_dot(r, e2);
                dmax = fmax(dmax, hypot(q[k][0], q[k][1]));
            }
            if (!near) continue;
            /* nearest point of the projected triangle to the axis (0 when it surrounds it) */
            double s1 = (q[1][0] - q[0][0]) * (-q[0][1]) - (q[1][1] - q[0][1]) * (-q[0][0]);
            double s2 = (q[2][0] - q[1][0]) * (-q[1][1]) - (q[2][1] - q[1][1]) * (-q[1][0]);
            double s3 = (q[0][0] - q[2][0]) * (-q[2][1]) - (q[0][1] - q[2][1]) * (-q[2][0]);
            int inside = (s1 >= 0 && s2 >= 0 && s3 >= 0) || (s1 <= 0 && s2 <= 0 && s3 <= 0);
            dmin = inside ? 0.0 : fmin(seg2_origin(q[0], q[1]), fmin(seg2_origin(q[1], q[2]), seg2_origin(q[2], q[0])));
        }
        double g = dmin > w->radius ? dmin - w->radius : dmax < w->radius ? w->radius - dmax : 0.0;
        if (g < gap) gap = g;
    }
    return gap;
}

/* the smallest distance from p to the meshes of every body welded with `body` (its group) */
static double group_distance(const ElbowModel *m, int body, const double p[3], int *has_mesh) {
    double best = HUGE_VAL;
    int root = model_body_root(m, body);
    *has_mesh = 0;
    for (int b = 0; b < m->nbodies; b++) {
        if (model_body_root(m, b) != root || m->meshes[b].ntriangles <= 0) continue;
        *has_mesh = 1;
        best = fmin(best, check_point_mesh_distance(p, &m->meshes[b]));
    }
    return best;
}

static double group_wrap_gap(const ElbowModel *m, const WrapDef *w, int *has_mesh) {
    double best = HUGE_VAL;
    int root = model_body_root(m, w->body);
    *has_mesh = 0;
    for (int b = 0; b < m->nbodies; b++) {
        if (model_body_root(m, b) != root || m->meshes[b].ntriangles <= 0) continue;
        *has_mesh = 1;
        best = fmin(best, check_wrap_mesh_gap(w, &m->meshes[b]));
    }
    return best;
}

int check_mesh_pronation(const ElbowModel *m, double *pronation) {
    const Mesh *r = &m->meshes[m->elbow.radius];
    if (r->nvertices <= 0) return -1;
    const double *u = m->pronation_axis, *o = m->elbow.druj;
    double smin = HUGE_VAL, smax = -HUGE_VAL;
    for (int i = 0; i < r->nvertices; i++) {
        double d[3];
        v3_sub(d, &r->vertices[3 * (size_t)i], o);
        double s = v3_dot(d, u);
        smin = fmin(smin, s);
        smax = fmax(smax, s);
    }
    double cut = smin + 0.2 * (smax - smin), c[3] = {0, 0, 0};
    int n = 0;
    for (int i = 0; i < r->nvertices; i++) {
        double d[3];
        v3_sub(d, &r->vertices[3 * (size_t)i], o);
        if (v3_dot(d, u) > cut) continue;
        v3_add(c, c, d);
        n++;
    }
    if (n == 0) return -1;
    v3_scale(c, c, 1.0 / n);
    /* lateral = radius_ref_dir (the flexion axis, T->C, made perpendicular to the pronation
     * axis), anterior = pronation axis x lateral */
    double ant[3];
    v3_cross(ant, u, m->radius_ref_dir);
    double phi = atan2(v3_dot(c, ant), v3_dot(c, m->radius_ref_dir)); /* 0 lateral, +90 deg anterior */
    double p = phi - 0.5 * ELBOW_PI;                                  /* lateral = supinated = -90 deg */
    if (p <= -ELBOW_PI) p += 2 * ELBOW_PI;
    *pronation = p;
    return 0;
}

/* the lengths of muscle i at the poses ps; 0, or 1 for a zero-length path */
static int lengths_one(const ElbowModel *m, int i, const PathPoses *ps, MuscleLengths *l) {
    const MuscleDef *md = &m->muscles[i];
    MuscleState ms;
    memset(&ms, 0, sizeof ms);
    path_compute(m, i, ps, &ms);
    memset(l, 0, sizeof *l);
    if (!(ms.length > 0)) return 1;
    l->path_length = ms.length;
    const MuscleLawClass *cls = muscle_law_class(md->law);
    const void *params = model_law_params(md, md->law);
    double active;
    cls->capacity(params, ms.length, 0.0, &active, &l->passive_force);
    l->max_force = cls->max_force(params);
    if (cls->fiber_lengths) {
        l->has_fiber = 1;
        cls->fiber_lengths(params, ms.length, &l->fiber_length, &l->tendon_length, &l->fiber_length_norm);
    }
    return 0;
}

int check_muscle_lengths(const ElbowModel *m, double flexion, double pronation, MuscleLengths *out, ElbowError *err) {
    ArmPose pose;
    kinematics_pose(m, flexion, pronation, 0, 0, &pose);
    PathPoses ps = kinematics_path_poses(&pose);
    for (int i = 0; i < m->nmuscles; i++)
        if (lengths_one(m, i, &ps, &out[i]))
            return elbow_fail(err, ELBOW_EXIT_SCENE, "%s: muscle '%s': its path has zero length (coincident points)",
                              m->scene_path, m->muscles[i].name);
    return 0;
}

int check_fit_tendon_slack(ElbowModel *m, ElbowError *err) {
    for (int i = 0; i < m->nmuscles; i++) {
        MuscleDef *md = &m->muscles[i];
        const MuscleLawClass *cls = muscle_law_class(md->law);
        void *params = model_law_params_mut(md, md->law);
        if (!cls->slack_is_auto || !cls->slack_is_auto(params)) continue;
        ArmPose pose;
        kinematics_pose(m, md->slack_pose[0], md->slack_pose[1], 0, 0, &pose);
        PathPoses ps = kinematics_path_poses(&pose);
        MuscleState ms;
        memset(&ms, 0, sizeof ms);
        path_compute(m, i, &ps, &ms);
        if (!(ms.length > 0) || cls->fit_slack(params, ms.length) < 0)
            return elbow_fail(err, ELBOW_EXIT_SCENE,
                              "%s: model.muscles.%s.%s.tendon_slack_length: auto: at slack_pose_deg [%.4g, %.4g] the "
                              "path is %.4g m, no longer than the optimal fibre; give a shorter optimal_fiber_length, "
                              "another slack_pose_deg, or a number",
                              m->scene_path, md->name, cls->section, RAD2DEG(md->slack_pose[0]),
                              RAD2DEG(md->slack_pose[1]), ms.length);
    }
    return 0;
}

static double wrap_deg(double a) {
    while (a > ELBOW_PI) a -= 2 * ELBOW_PI;
    while (a <= -ELBOW_PI) a += 2 * ELBOW_PI;
    return RAD2DEG(a);
}

int check_model_placement(ElbowModel *m) {
    int before = m->nwarnings;
    const CheckDef *c = &m->checks;
    int has;
    /* muscle points and wrap surfaces against their bones */
    for (int i = 0; i < m->nmuscles; i++) {
        const MuscleDef *md = &m->muscles[i];
        for (int k = 0; k < md->npoints; k++) {
            const PathPointDef *pp = &md->points[k];
            double d = group_distance(m, pp->body, pp->point, &has);
            int via = k > 0 && k < md->npoints - 1; /* not the origin or the insertion */
            double limit = via ? c->via_to_bone : c->point_to_bone;
            if (has && d > limit)
                model_add_warning(m,
                                  "muscle '%s' path[%d] (%s) on '%s': %.1f mm from the bone's surface (more than "
                                  "model.checks.%s %.3g): the %s may not follow the mesh",
                                  md->name, k, via ? "via point" : k == 0 ? "origin" : "insertion", m->bodies[pp->body].name,
                                  d * 1e3, via ? "via_point_to_bone_mm" : "point_to_bone_mm", limit * 1e3,
                                  via ? "via point" : "attachment");
        }
        for (int k = 0; k < md->nwraps; k++) {
            const WrapDef *w = &md->wraps[k];
            double g = group_wrap_gap(m, w, &has);
            if (has && g > c->wrap_to_bone)
                model_add_warning(m,
                                  "muscle '%s' wrap[%d] (%s on '%s'): its surface is %.1f mm from the bone (more than "
                                  "model.checks.wrap_to_bone_mm %.3g): it does not sit against the bone",
                                  md->name, k, wrap_kind_names[w->kind], m->bodies[w->body].name, g * 1e3,
                                  c->wrap_to_bone * 1e3);
        }
    }
    /* joint centres against the bones they join */
    const ElbowDef *e = &m->elbow;
    struct {
        const char *name;
        const double *at;
        int a, b;
    } joints[3] = {{"trochlea", e->trochlea, e->humerus, e->ulna},
                   {"capitulum", e->capitulum, e->humerus, e->radius},
                   {"druj", e->druj, e->ulna, e->radius}};
    for (int j = 0; j < 3; j++)
        for (int s = 0; s < 2; s++) {
            int body = s ? joints[j].b : joints[j].a;
            double d = group_distance(m, body, joints[j].at, &has);
            if (has && d > c->joint_to_bone)
                model_add_warning(m,
                                  "model.elbow.%s: the joint centre is %.1f mm from the surface of '%s', a bone it "
                                  "joins (more than model.checks.joint_to_bone_mm %.3g)",
                                  joints[j].name, d * 1e3, m->bodies[body].name, c->joint_to_bone * 1e3);
        }
    /* the forearm as drawn against mesh_pronation_deg */
    double measured;
    if (check_mesh_pronation(m, &measured) == 0) {
        double diff = wrap_deg(measured - e->mesh_pronation);
        if (fabs(diff) > RAD2DEG(c->pronation_tolerance))
            model_add_warning(m,
                              "model.elbow.mesh_pronation_deg: %.4g deg is declared, but the radius mesh is drawn at "
                              "about %.0f deg (its distal end lies %s of the ulnar head; -90 = supinated, radius "
                              "lateral; 0 = neutral, anterior; 90 = prone, medial): radius and ulna would cross wrongly",
                              RAD2DEG(e->mesh_pronation), RAD2DEG(measured),
                              fabs(RAD2DEG(measured) + 90) <= 45 ? "lateral"
                              : fabs(RAD2DEG(measured)) <= 45    ? "anterior"
                              : fabs(RAD2DEG(measured) - 90) <= 45 ? "medial"
                                                                  : "posterior");
    }
    /* forces at the initial pose (locked coordinates at their lock) */
    const ExperimentDef *x = &m->experiment;
    double q0 = x->lock_flexion ? x->lock_flexion_value : x->initial_flexion;
    double q1 = x->lock_pronation ? x->lock_pronation_value : x->initial_pronation;
    ArmPose pose;
    kinematics_pose(m, q0, q1, 0, 0, &pose);
    PathPoses ps = kinematics_path_poses(&pose);
    for (int i = 0; i < m->nmuscles; i++) {
        MuscleLengths l;
        const MuscleDef *md = &m->muscles[i];
        if (lengths_one(m, i, &ps, &l)) continue; /* a zero-length path is an error elsewhere */
        const MuscleLawClass *cls = muscle_law_class(md->law);
        int stretched = l.has_fiber && l.fiber_length_norm > 1.7;
        int too_much = l.passive_force > l.max_force;
        if (!stretched && !too_much) continue;
        char fib[160] = "";
        if (l.has_fiber)
            snprintf(fib, sizeof fib, ", fibre %.4g m = %.3g optimal lengths, tendon %.4g m", l.fiber_length,
                     l.fiber_length_norm, l.tendon_length);
        model_add_warning(m,
                          "muscle '%s': at the initial pose (flexion %.4g, pronation %.4g deg) its passive force is "
                          "%.6g N = %.3g x F0 (%.6g N)%s at a path of %.4g m: %s; `elbowsim lengths` prints the "
                          "lengths at any pose, and %s.tendon_slack_length: auto fits it",
                          md->name, RAD2DEG(q0), RAD2DEG(q1), l.passive_force, l.passive_force / l.max_force,
                          l.max_force, fib, l.path_length,
                          l.has_fiber ? "the tendon slack length is likely too short for this path"
                                      : "check the law's rest length",
                          cls->section);
    }
    return m->nwarnings - before;
}
