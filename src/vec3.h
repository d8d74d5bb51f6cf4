/* Small 3-vector and 3x3-matrix helpers (double, header-only).
 * Matrices are row-major double[9]; R * v rotates a body-frame vector into the world. */
#ifndef ELBOW_VEC3_H
#define ELBOW_VEC3_H

#include <math.h>

#define ELBOW_PI 3.14159265358979323846
#define DEG2RAD(d) ((d) * (ELBOW_PI / 180.0))
#define RAD2DEG(r) ((r) * (180.0 / ELBOW_PI))

static inline void v3_set(double o[3], double x, double y, double z) { o[0] = x; o[1] = y; o[2] = z; }
static inline void v3_copy(double o[3], const double a[3]) { o[0] = a[0]; o[1] = a[1]; o[2] = a[2]; }
static inline void v3_add(double o[3], const double a[3], const double b[3]) {
    o[0] = a[0] + b[0]; o[1] = a[1] + b[1]; o[2] = a[2] + b[2];
}
static inline void v3_sub(double o[3], const double a[3], const double b[3]) {
    o[0] = a[0] - b[0]; o[1] = a[1] - b[1]; o[2] = a[2] - b[2];
}
static inline void v3_scale(double o[3], const double a[3], double s) {
    o[0] = a[0] * s; o[1] = a[1] * s; o[2] = a[2] * s;
}
/* o = a + s * b */
static inline void v3_madd(double o[3], const double a[3], const double b[3], double s) {
    o[0] = a[0] + s * b[0]; o[1] = a[1] + s * b[1]; o[2] = a[2] + s * b[2];
}
static inline double v3_dot(const double a[3], const double b[3]) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}
static inline void v3_cross(double o[3], const double a[3], const double b[3]) {
    double x = a[1] * b[2] - a[2] * b[1], y = a[2] * b[0] - a[0] * b[2], z = a[0] * b[1] - a[1] * b[0];
    o[0] = x; o[1] = y; o[2] = z;
}
static inline double v3_norm(const double a[3]) { return sqrt(v3_dot(a, a)); }
static inline double v3_dist(const double a[3], const double b[3]) {
    double d[3]; v3_sub(d, a, b); return v3_norm(d);
}
/* normalises in place; returns the old length (0 leaves the vector unchanged) */
static inline double v3_normalize(double a[3]) {
    double n = v3_norm(a);
    if (n > 0.0) { a[0] /= n; a[1] /= n; a[2] /= n; }
    return n;
}

/* o = M v */
static inline void m3_mulv(double o[3], const double m[9], const double v[3]) {
    double x = m[0] * v[0] + m[1] * v[1] + m[2] * v[2];
    double y = m[3] * v[0] + m[4] * v[1] + m[5] * v[2];
    double z = m[6] * v[0] + m[7] * v[1] + m[8] * v[2];
    o[0] = x; o[1] = y; o[2] = z;
}
/* o = M^T v */
static inline void m3_tmulv(double o[3], const double m[9], const double v[3]) {
    double x = m[0] * v[0] + m[3] * v[1] + m[6] * v[2];
    double y = m[1] * v[0] + m[4] * v[1] + m[7] * v[2];
    double z = m[2] * v[0] + m[5] * v[1] + m[8] * v[2];
    o[0] = x; o[1] = y; o[2] = z;
}
/* o = A B */
static inline void m3_mul(double o[9], const double a[9], const double b[9]) {
    double r[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++)
            r[3 * i + j] = a[3 * i] * b[j] + a[3 * i + 1] * b[3 + j] + a[3 * i + 2] * b[6 + j];
    for (int k = 0; k < 9; k++) o[k] = r[k];
}
static inline void m3_identity(double o[9]) {
    for (int k = 0; k < 9; k++) o[k] = (k % 4 == 0) ? 1.0 : 0.0;
}
/* rotation by angle [rad] about a unit axis (Rodrigues) */
static inline void m3_axis_angle(double o[9], const double u[3], double angle) {
    double c = cos(angle), s = sin(angle), t = 1.0 - c;
    double x = u[0], y = u[1], z = u[2];
    o[0] = t * x * x + c;     o[1] = t * x * y - s * z; o[2] = t * x * z + s * y;
    o[3] = t * x * y + s * z; o[4] = t * y * y + c;     o[5] = t * y * z - s * x;
    o[6] = t * x * z - s * y; o[7] = t * y * z + s * x; o[8] = t * z * z + c;
}
/* body-fixed X-Y-Z rotation (OpenSim xyz_body_rotation): R = Rx(rx) Ry(ry) Rz(rz), angles in rad */
static inline void m3_from_xyz_body(double o[9], double rx, double ry, double rz) {
    const double ex[3] = {1, 0, 0}, ey[3] = {0, 1, 0}, ez[3] = {0, 0, 1};
    double a[9], b[9], c[9];
    m3_axis_angle(a, ex, rx);
    m3_axis_angle(b, ey, ry);
    m3_axis_angle(c, ez, rz);
    m3_mul(o, a, b);
    m3_mul(o, o, c);
}

#endif
