/* Muscle path geometry: via points, conditional points, wrapping cylinders.
 *
 * A path is the chain of its active points (conditional points drop out while their
 * coordinate is outside their range). A wrap cylinder on the segment after point a replaces
 * the straight line a -> a+1, when that line would cut through the cylinder, by the
 * geodesic over the cylinder's surface on the chosen side (`side`: the direction the
 * path turns about the axis; a straight line turning the other way is forced round the
 * cylinder, as OpenSim's wrap quadrants do): straight to a tangent point T1,
 * a helical arc to T2, straight on. In the cylinder frame (axis z, radius r) with the end
 * points' projections p, q at distances dp, dq from the axis:
 *     T1 at angle(p) + s acos(r/dp),  T2 at angle(q) - s acos(r/dq),   s = side (+1/-1)
 *     planar length  l = |p - T1| + r * sweep + |T2 - q|,  sweep in [0, 2 pi) in direction s
 *     3D length      L = sqrt(l^2 + (zq - zp)^2)        (the unrolled cylinder is a plane)
 * and the axial coordinate varies linearly with the unrolled arc length.
 *
 * Kinematics (exact, no finite differences). With u_k the unit vector of straight segment
 * k (from point k to k+1) and the arc's end points fixed on the cylinder's body at this
 * instant (the tangent points move along the surface, but the geodesic is stationary, so
 * that motion does not change the length to first order):
 *     dL/dt  = sum_k u_k . (v_{k+1} - v_k)
 *     dL/dq  = sum_k u_k . (J_{k+1} - J_k),   J = dx/dq:  f x (x - T) for forearm points
 *              (flexion, axis f through the trochlea T), p x (x - C) for radius points
 *              (pronation, axis p through the capitulum C), 0 otherwise
 *     moment arm r_q = -dL/dq (OpenSim's sign: positive for flexors and pronators)
 * Forces: each point is pulled towards its straight neighbours, F_k = T (u_k - u_{k-1})
 * (u = 0 across an arc, so the arc's ends press on the cylinder's body); the power they
 * deliver is sum F_k . v_k = -T dL/dt, the muscle's mechanical power. */
#include "path.h"

#include <math.h>
#include <string.h>

#include "vec3.h"

#define PATH_MAX_WRAP_TRAVEL (1.5 * ELBOW_PI)

/* world point -> cylinder coordinates (u, v along e1, e2; z along the axis) */
static void to_cyl(const SimState *s, const WrapCylinderDef *w, const double x[3], double c[3]) {
    int r = model_body_root(s->model, w->body);
    const double *R = s->pose_R[r], *t = s->pose_t[r];
    double d[3], p[3];
    v3_sub(d, x, t);
    m3_tmulv(p, R, d); /* reference frame of the wrap's body */
    v3_sub(p, p, w->center);
    c[0] = v3_dot(p, w->e1);
    c[1] = v3_dot(p, w->e2);
    c[2] = v3_dot(p, w->axis);
}

/* cylinder coordinates -> reference frame of the wrap's body */
static void from_cyl(const WrapCylinderDef *w, const double c[3], double p[3]) {
    for (int k = 0; k < 3; k++) p[k] = w->center[k] + c[0] * w->e1[k] + c[1] * w->e2[k] + c[2] * w->axis[k];
}

typedef struct {
    int wraps;           /* 1 if the segment goes over the cylinder */
    double t1[3], t2[3]; /* tangent points, cylinder coordinates */
    double th1, sweep;   /* start angle and signed sweep [rad] */
    double arc_length;   /* [m] 3D length of the helical arc */
} WrapResult;

/* geodesic of segment P -> Q over cylinder w (P, Q in cylinder coordinates) */
static void wrap_solve(const WrapCylinderDef *w, const double P[3], const double Q[3], WrapResult *out) {
    const double r = w->radius;
    out->wraps = 0;
    double dp = hypot(P[0], P[1]), dq = hypot(Q[0], Q[1]);
    if (dp <= r || dq <= r) return; /* an end inside the cylinder: leave it straight */
    /* The path turns about the axis in the direction `side`: travel = the angle from P to
     * Q in that direction. It touches the cylinder when the travel exceeds the two tangent
     * angles (below pi that is exactly when the straight line would cut the cylinder;
     * above pi the straight line passes on the other side, so the muscle is held round
     * the cylinder's side). More than three quarters of a turn means the ends have
     * rotated past each other and the muscle slips off (a tendon does not coil). */
    double side = w->side >= 0 ? 1.0 : -1.0;
    double ap = atan2(P[1], P[0]), aq = atan2(Q[1], Q[0]);
    double travel = fmod(side * (aq - ap), 2 * ELBOW_PI);
    if (travel < 0) travel += 2 * ELBOW_PI;
    double alpha_p = acos(r / dp), alpha_q = acos(r / dq);
    double sweep = travel - alpha_p - alpha_q;
    if (sweep <= 0 || travel > PATH_MAX_WRAP_TRAVEL) return;
    double th1 = ap + side * alpha_p;
    double l1 = sqrt(dp * dp - r * r), l2 = sqrt(dq * dq - r * r), la = r * sweep;
    double l = l1 + la + l2, dz = Q[2] - P[2];
    double z1 = P[2] + dz * l1 / l, z2 = P[2] + dz * (l1 + la) / l;
    v3_set(out->t1, r * cos(th1), r * sin(th1), z1);
    v3_set(out->t2, r * cos(th1 + side * sweep), r * sin(th1 + side * sweep), z2);
    out->th1 = th1;
    out->sweep = side * sweep;
    out->arc_length = hypot(la, z2 - z1);
    out->wraps = 1;
}

/* a path point is in the path unless it is conditional and its coordinate is out of range */
static int point_active(const SimState *s, const PathPointDef *pd) {
    if (!pd->conditional) return 1;
    double q = pd->coordinate == COORD_FLEXION ? s->flexion : s->pronation;
    return q >= pd->range_min && q <= pd->range_max;
}

/* dx/dq for a point on body root r at world x */
static void jacobians(const SimState *s, int r, const double x[3], double jf[3], double jp[3]) {
    const ElbowDef *d = &s->model->elbow;
    double rel[3];
    if (r == d->humerus) {
        v3_set(jf, 0, 0, 0);
    } else {
        v3_sub(rel, x, s->trochlea_w);
        v3_cross(jf, s->axis_flexion_w, rel);
    }
    if (r == d->radius) {
        v3_sub(rel, x, s->capitulum_w);
        v3_cross(jp, s->axis_pronation_w, rel);
    } else {
        v3_set(jp, 0, 0, 0);
    }
}

void path_update(SimState *s, int i) {
    const ElbowModel *m = s->model;
    const MuscleDef *md = &m->muscles[i];
    MuscleState *ms = &s->muscle[i];
    double vel[SIM_MAX_PATH_SEGMENTS][3];
    double arc_len[SIM_MAX_PATH_SEGMENTS];
    int n = 0;
    for (int k = 0; k < md->npoints; k++) {
        const PathPointDef *pd = &md->points[k];
        if (!point_active(s, pd)) continue;
        int r = model_body_root(m, pd->body);
        sim_cached_point(s, r, pd->point, ms->point_world[n], vel[n]);
        ms->point_body[n] = r;
        v3_copy(ms->point_ref[n], pd->point);
        ms->wrapped[n] = 0;
        arc_len[n] = 0;
        n++;
        /* a wrap on the segment that starts at this definition point */
        for (int w = 0; w < md->nwraps; w++) {
            const WrapCylinderDef *wd = &md->wraps[w];
            if (wd->after_point != k) continue;
            /* next active definition point */
            int k2 = k + 1;
            while (k2 < md->npoints && !point_active(s, &md->points[k2])) k2++;
            if (k2 >= md->npoints) continue;
            double xq[3], P[3], Q[3];
            sim_cached_point(s, model_body_root(m, md->points[k2].body), md->points[k2].point, xq, NULL);
            to_cyl(s, wd, ms->point_world[n - 1], P);
            to_cyl(s, wd, xq, Q);
            WrapResult wr;
            wrap_solve(wd, P, Q, &wr);
            if (!wr.wraps || n + 2 > SIM_MAX_PATH_SEGMENTS - 1) continue;
            int rb = model_body_root(m, wd->body);
            double ref[3];
            const double *tps[2] = {wr.t1, wr.t2};
            for (int e = 0; e < 2; e++) {
                from_cyl(wd, tps[e], ref);
                sim_cached_point(s, rb, ref, ms->point_world[n], vel[n]);
                ms->point_body[n] = rb;
                v3_copy(ms->point_ref[n], ref);
                ms->wrapped[n] = 0;
                arc_len[n] = 0;
                n++;
            }
            ms->wrapped[n - 2] = w + 1; /* segment T1 -> T2 is the arc */
            arc_len[n - 2] = wr.arc_length;
        }
    }
    ms->nactive = n;
    double L = 0, speed = 0, dLf = 0, dLp = 0;
    double jf0[3], jp0[3], jf1[3], jp1[3];
    if (n > 0) jacobians(s, ms->point_body[0], ms->point_world[0], jf0, jp0);
    for (int k = 0; k + 1 < n; k++) {
        jacobians(s, ms->point_body[k + 1], ms->point_world[k + 1], jf1, jp1);
        if (ms->wrapped[k]) {
            v3_set(ms->unit[k], 0, 0, 0);
            L += arc_len[k];
        } else {
            double *u = ms->unit[k], dv[3], dj[3];
            v3_sub(u, ms->point_world[k + 1], ms->point_world[k]);
            double len = v3_normalize(u);
            L += len;
            if (len > 0) {
                v3_sub(dv, vel[k + 1], vel[k]);
                speed += v3_dot(u, dv);
                v3_sub(dj, jf1, jf0);
                dLf += v3_dot(u, dj);
                v3_sub(dj, jp1, jp0);
                dLp += v3_dot(u, dj);
            }
        }
        v3_copy(jf0, jf1);
        v3_copy(jp0, jp1);
    }
    ms->length = L;
    ms->speed = speed;
    ms->moment_arm[0] = -dLf;
    ms->moment_arm[1] = -dLp;
}

void path_apply_tension(SimState *s, int i, double tension) {
    MuscleState *ms = &s->muscle[i];
    const int humerus = s->model->elbow.humerus;
    const int n = ms->nactive;
    double u_prev[3] = {0, 0, 0};
    for (int k = 0; k < n; k++) {
        double u[3] = {0, 0, 0};
        if (k + 1 < n) v3_copy(u, ms->unit[k]); /* from path_update; 0 across an arc */
        double f[3];
        v3_sub(f, u, u_prev);
        v3_scale(f, f, tension);
        int r = ms->point_body[k];
        if (r != humerus) {
            const double *x = ms->point_world[k];
            dBodyAddForceAtPos(s->body[r], f[0], f[1], f[2], x[0], x[1], x[2]);
        }
        v3_copy(u_prev, u);
    }
}

int path_polyline(const SimState *s, int i, double (*out)[3], int max) {
    const MuscleState *ms = &s->muscle[i];
    const MuscleDef *md = &s->model->muscles[i];
    int n = 0;
    for (int k = 0; k < ms->nactive && n < max; k++) {
        v3_copy(out[n++], ms->point_world[k]);
        if (k + 1 < ms->nactive && ms->wrapped[k]) {
            const WrapCylinderDef *wd = &md->wraps[ms->wrapped[k] - 1];
            double a[3], b[3];
            to_cyl(s, wd, ms->point_world[k], a);
            to_cyl(s, wd, ms->point_world[k + 1], b);
            double th1 = atan2(a[1], a[0]), th2 = atan2(b[1], b[0]);
            double side = wd->side >= 0 ? 1.0 : -1.0;
            double sweep = fmod(side * (th2 - th1), 2 * ELBOW_PI);
            if (sweep < 0) sweep += 2 * ELBOW_PI;
            int r = model_body_root(s->model, wd->body);
            const int samples = 8;
            for (int j = 1; j < samples && n < max; j++) {
                double f = (double)j / samples, c[3], ref[3];
                double th = th1 + side * sweep * f;
                v3_set(c, wd->radius * cos(th), wd->radius * sin(th), a[2] + (b[2] - a[2]) * f);
                from_cyl(wd, c, ref);
                sim_cached_point(s, r, ref, out[n++], NULL);
            }
        }
    }
    return n;
}
