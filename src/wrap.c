/* Wrap-surface geometry: cylinders and spheres, in the wrap body's reference frame.
 *
 * CYLINDER. The straight line P -> Q, when it would cut through the cylinder, is replaced by
 * the geodesic over the cylinder's surface on the chosen side (`side`: the direction the path
 * turns about the axis; a straight line turning the other way is forced round the cylinder, as
 * OpenSim's wrap quadrants do): straight to a tangent point T1, a helical arc to T2, straight
 * on. In the cylinder frame (axis z, radius r) with the end points' projections p, q at
 * distances dp, dq from the axis:
 *     T1 at angle(p) + s acos(r/dp),  T2 at angle(q) - s acos(r/dq),   s = side (+1/-1)
 *     (computed as rotations of p and q by those angles' cosines and sines: one atan2 per wrap)
 *     planar length  l = |p - T1| + r * sweep + |T2 - q|,  sweep in [0, 2 pi) in direction s
 *     3D length      L = sqrt(l^2 + (zq - zp)^2)        (the unrolled cylinder is a plane)
 * and the axial coordinate varies linearly with the unrolled arc length.
 *
 * SPHERE (as OpenSim's WrapSphere and MuJoCo's sphere wrapping). The shortest path from P to Q
 * outside a ball lies in the plane through P, Q and the centre C (reflecting a path in that
 * plane does not change its length, and the shortest path is unique unless P, C, Q are
 * collinear). In that plane it is the circle problem: with p = P - C, q = Q - C, dp = |p|,
 * dq = |q|, theta = the angle between p and q (0..pi):
 *     T1 at angle acos(r/dp) from p towards q,  T2 at angle acos(r/dq) from q towards p,
 *     sweep = theta - acos(r/dp) - acos(r/dq);  the path wraps iff sweep > 0 (exactly when the
 *     straight segment cuts the ball), and then
 *     L = sqrt(dp^2 - r^2) + r sweep + sqrt(dq^2 - r^2)
 * with the great-circle arc T1 -> T2. Side: always the shorter way round (`side` is not used);
 * the path therefore flips sides when P, C, Q pass through collinear. In that degenerate case
 * (|p x q| <= 1e-12 dp dq, the segment through the centre) the plane is the one containing p
 * and the wrap's e1 (or e2 if e1 is along p): a fixed, documented choice.
 * An end inside the surface (dp <= r or dq <= r) leaves the segment straight.
 */
#include "wrap.h"

#include <math.h>

#include "vec3.h"

#define WRAP_MAX_CYLINDER_TRAVEL (1.5 * ELBOW_PI)

const char *const wrap_kind_names[WRAP_KIND_COUNT] = {"cylinder", "sphere"};

void wrap_complete_frame(WrapDef *w) {
    double t[3] = {1, 0, 0};
    if (fabs(w->axis[0]) > 0.9) v3_set(t, 0, 1, 0);
    v3_madd(w->e1, t, w->axis, -v3_dot(t, w->axis));
    v3_normalize(w->e1);
    v3_cross(w->e2, w->axis, w->e1);
}

/* ------------------------------------------------------------------ cylinder --- */

/* reference-frame point -> cylinder coordinates (u, v along e1, e2; z along the axis) */
static void to_cyl(const WrapDef *w, const double x[3], double c[3]) {
    double p[3];
    v3_sub(p, x, w->center);
    c[0] = v3_dot(p, w->e1);
    c[1] = v3_dot(p, w->e2);
    c[2] = v3_dot(p, w->axis);
}

/* cylinder coordinates -> reference frame */
static void from_cyl(const WrapDef *w, const double c[3], double p[3]) {
    for (int k = 0; k < 3; k++) p[k] = w->center[k] + c[0] * w->e1[k] + c[1] * w->e2[k] + c[2] * w->axis[k];
}

static void cylinder_solve(const WrapDef *w, const double Pref[3], const double Qref[3], WrapResult *out) {
    const double r = w->radius, r2 = r * r;
    double P[3], Q[3];
    to_cyl(w, Pref, P);
    to_cyl(w, Qref, Q);
    const double dp2 = P[0] * P[0] + P[1] * P[1], dq2 = Q[0] * Q[0] + Q[1] * Q[1];
    if (dp2 <= r2 || dq2 <= r2) return; /* an end inside the cylinder: leave it straight */
    /* The path turns about the axis in the direction `side`: travel = the angle from P to
     * Q in that direction. It touches the cylinder when the travel exceeds the two tangent
     * angles (below pi that is exactly when the straight line would cut the cylinder;
     * above pi the straight line passes on the other side, so the muscle is held round
     * the cylinder's side). More than three quarters of a turn means the ends have
     * rotated past each other and the muscle slips off (a tendon does not coil).
     * Without angles (one atan2 in all): cos(travel) dp dq = P.Q = c and
     * sin(travel) dp dq = side (P x Q)_z = sn; the tangent angles alpha have cos = r/d and
     * sin = l/d with l = sqrt(d^2 - r^2), the straight length to the tangent point. */
    const double side = w->side >= 0 ? 1.0 : -1.0;
    const double c = P[0] * Q[0] + P[1] * Q[1], sn = side * (P[0] * Q[1] - P[1] * Q[0]);
    if (sn < 0 && c > 0) return; /* travel in (3 pi/2, 2 pi): slipped off */
    const double l1 = sqrt(dp2 - r2), l2 = sqrt(dq2 - r2);
    /* travel <= alpha_p + alpha_q (< pi): no contact; travel > pi (sn < 0) always wraps; in
     * [0, pi] compare cosines: cos(alpha_p + alpha_q) dp dq = r^2 - l1 l2 */
    if (sn >= 0 && c >= r2 - l1 * l2) return;
    /* tangent points: p turned by side alpha_p and q by -side alpha_q, scaled to radius r:
     * T1 = (r/dp^2) (r p + side l1 p_perp), T2 = (r/dq^2) (r q - side l2 q_perp), perp(x, y) = (-y, x) */
    const double kp = r / dp2, kq = r / dq2;
    const double t1x = kp * (r * P[0] - side * l1 * P[1]), t1y = kp * (r * P[1] + side * l1 * P[0]);
    const double t2x = kq * (r * Q[0] + side * l2 * Q[1]), t2y = kq * (r * Q[1] - side * l2 * Q[0]);
    /* sweep = the arc from T1 to T2 in direction side, in (0, 3 pi/2] */
    const double cc = t1x * t2x + t1y * t2y;
    double sweep = atan2(side * (t1x * t2y - t1y * t2x), cc);
    if (sweep < 0) sweep = cc > 0 ? 0.0 : sweep + 2 * ELBOW_PI; /* (a rounding below 0 is 0) */
    double la = r * sweep;
    double l = l1 + la + l2, dz = Q[2] - P[2];
    double z1 = P[2] + dz * l1 / l, z2 = P[2] + dz * (l1 + la) / l;
    double c1[3], c2[3];
    v3_set(c1, t1x, t1y, z1);
    v3_set(c2, t2x, t2y, z2);
    from_cyl(w, c1, out->t1);
    from_cyl(w, c2, out->t2);
    out->arc_length = sqrt(la * la + (z2 - z1) * (z2 - z1));
    out->wraps = 1;
}

static void cylinder_arc_point(const WrapDef *w, const double t1[3], const double t2[3], double f, double out[3]) {
    double a[3], b[3], c[3];
    to_cyl(w, t1, a);
    to_cyl(w, t2, b);
    double th1 = atan2(a[1], a[0]), th2 = atan2(b[1], b[0]);
    double side = w->side >= 0 ? 1.0 : -1.0;
    double sweep = fmod(side * (th2 - th1), 2 * ELBOW_PI);
    if (sweep < 0) sweep += 2 * ELBOW_PI;
    double th = th1 + side * sweep * f;
    v3_set(c, w->radius * cos(th), w->radius * sin(th), a[2] + (b[2] - a[2]) * f);
    from_cyl(w, c, out);
}

/* -------------------------------------------------------------------- sphere --- */

static void sphere_solve(const WrapDef *w, const double Pref[3], const double Qref[3], WrapResult *out) {
    const double r = w->radius;
    double p[3], q[3];
    v3_sub(p, Pref, w->center);
    v3_sub(q, Qref, w->center);
    double dp = v3_norm(p), dq = v3_norm(q);
    if (dp <= r || dq <= r) return; /* an end inside the sphere: leave it straight */
    /* in-plane basis: ex along p, ey in the plane of p and q, towards q */
    double ex[3], ey[3], n[3];
    v3_scale(ex, p, 1.0 / dp);
    v3_cross(n, p, q);
    double nn = v3_norm(n);
    if (nn > 1e-12 * dp * dq) {
        v3_cross(ey, n, ex);
        v3_normalize(ey);
    } else { /* P, C, Q collinear: the plane through p and e1 (or e2) */
        const double *ref = fabs(v3_dot(w->e1, ex)) < 0.9 ? w->e1 : w->e2;
        v3_madd(ey, ref, ex, -v3_dot(ref, ex));
        v3_normalize(ey);
    }
    double theta = atan2(v3_dot(q, ey), v3_dot(q, ex)); /* 0..pi */
    double alpha_p = acos(r / dp), alpha_q = acos(r / dq);
    double sweep = theta - alpha_p - alpha_q;
    if (!(sweep > 0)) return;
    double th2 = theta - alpha_q;
    for (int k = 0; k < 3; k++) {
        out->t1[k] = w->center[k] + r * (cos(alpha_p) * ex[k] + sin(alpha_p) * ey[k]);
        out->t2[k] = w->center[k] + r * (cos(th2) * ex[k] + sin(th2) * ey[k]);
    }
    out->arc_length = r * sweep;
    out->wraps = 1;
}

/* the great circle through t1 and t2 (spherical linear interpolation about the centre) */
static void sphere_arc_point(const WrapDef *w, const double t1[3], const double t2[3], double f, double out[3]) {
    double u[3], v[3], x[3];
    v3_sub(u, t1, w->center);
    v3_sub(v, t2, w->center);
    v3_normalize(u);
    v3_normalize(v);
    v3_cross(x, u, v);
    double th = atan2(v3_norm(x), v3_dot(u, v));
    double s = sin(th);
    double a = s > 1e-12 ? sin((1.0 - f) * th) / s : 1.0 - f, b = s > 1e-12 ? sin(f * th) / s : f;
    for (int k = 0; k < 3; k++) out[k] = w->center[k] + w->radius * (a * u[k] + b * v[k]);
}

/* -------------------------------------------------------------- dispatch --- */

void wrap_solve(const WrapDef *w, const double P[3], const double Q[3], WrapResult *out) {
    out->wraps = 0;
    if (w->kind == WRAP_SPHERE) sphere_solve(w, P, Q, out);
    else cylinder_solve(w, P, Q, out);
}

void wrap_arc_point(const WrapDef *w, const double t1[3], const double t2[3], double f, double out[3]) {
    if (w->kind == WRAP_SPHERE) sphere_arc_point(w, t1, t2, f, out);
    else cylinder_arc_point(w, t1, t2, f, out);
}
