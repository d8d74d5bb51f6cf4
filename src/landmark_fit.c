/* landmark_fit: similarity (Umeyama), affine (least squares) and thin-plate-spline maps fitted
 * to corresponding landmarks; see landmark_fit.h. Linear algebra by GSL (SVD, least squares,
 * LU). No allocation outside the fit itself. */
#include "landmark_fit.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_linalg.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_multifit.h>
#include <gsl/gsl_vector.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "vec3.h"

const char *const fit_kind_names[FIT_KIND_COUNT] = {"similarity", "affine", "tps"};

int landmark_fit_min_points(FitKind kind) { return kind == FIT_SIMILARITY ? 3 : 4; }

static void mean_of(const double (*p)[3], int n, double mu[3]) {
    v3_set(mu, 0, 0, 0);
    for (int i = 0; i < n; i++) v3_add(mu, mu, p[i]);
    v3_scale(mu, mu, 1.0 / n);
}

/* the singular values s[0] >= s[1] >= s[2] of the centred points (their spread along the
 * main direction, across it in the main plane, and out of that plane) */
static int spread(const double (*p)[3], int n, double s[3]) {
    int rows = n < 3 ? 3 : n;
    gsl_matrix *a = gsl_matrix_calloc((size_t)rows, 3);
    gsl_matrix *v = gsl_matrix_alloc(3, 3);
    gsl_vector *sv = gsl_vector_alloc(3), *work = gsl_vector_alloc(3);
    int rc = -1;
    if (a && v && sv && work) {
        double mu[3];
        mean_of(p, n, mu);
        for (int i = 0; i < n; i++)
            for (int k = 0; k < 3; k++) gsl_matrix_set(a, (size_t)i, (size_t)k, p[i][k] - mu[k]);
        if (gsl_linalg_SV_decomp(a, v, sv, work) == GSL_SUCCESS) {
            for (int k = 0; k < 3; k++) s[k] = gsl_vector_get(sv, (size_t)k);
            rc = 0;
        }
    }
    gsl_matrix_free(a);
    gsl_matrix_free(v);
    gsl_vector_free(sv);
    gsl_vector_free(work);
    return rc;
}

#define DEGENERATE_RATIO 0.01 /* spread across / extent below this: collinear or coplanar */

static int check_points(const double (*p)[3], int n, int need_3d, const char *which, char *err, size_t errsz) {
    double s[3];
    if (spread(p, n, s)) return snprintf(err, errsz, "the %s landmarks: singular value decomposition failed", which), -1;
    if (!(s[0] > 0)) return snprintf(err, errsz, "the %s landmarks all coincide", which), -1;
    if (s[1] < DEGENERATE_RATIO * s[0])
        return snprintf(err, errsz,
                        "the %s landmarks are (nearly) collinear: their spread across their line is %.2g %% of "
                        "their extent along it (at least %g %% needed); add a landmark off that line",
                        which, 100 * s[1] / s[0], 100 * DEGENERATE_RATIO),
               -1;
    if (need_3d && s[2] < DEGENERATE_RATIO * s[0])
        return snprintf(err, errsz,
                        "the %s landmarks are (nearly) coplanar: their spread out of their plane is %.2g %% of "
                        "their extent (at least %g %% needed for an affine or thin-plate-spline fit); add a "
                        "landmark off that plane, or use the similarity fit",
                        which, 100 * s[2] / s[0], 100 * DEGENERATE_RATIO),
               -1;
    return 0;
}

/* Umeyama 1991: the least-squares similarity y = s R x + t */
static int fit_similarity(const double (*x)[3], const double (*y)[3], int n, double *scale, double R[9],
                          double t[3]) {
    double mx[3], my[3], var = 0;
    mean_of(x, n, mx);
    mean_of(y, n, my);
    gsl_matrix *cov = gsl_matrix_calloc(3, 3), *v = gsl_matrix_alloc(3, 3);
    gsl_vector *sv = gsl_vector_alloc(3), *work = gsl_vector_alloc(3);
    int rc = -1;
    if (cov && v && sv && work) {
        for (int i = 0; i < n; i++) {
            double dx[3], dy[3];
            v3_sub(dx, x[i], mx);
            v3_sub(dy, y[i], my);
            var += v3_dot(dx, dx) / n;
            for (int r = 0; r < 3; r++)
                for (int c = 0; c < 3; c++)
                    gsl_matrix_set(cov, (size_t)r, (size_t)c, gsl_matrix_get(cov, (size_t)r, (size_t)c) + dy[r] * dx[c] / n);
        }
        if (gsl_linalg_SV_decomp(cov, v, sv, work) == GSL_SUCCESS && var > 0) { /* cov = U D V^T, cov <- U */
            double U[9], V[9];
            for (int r = 0; r < 3; r++)
                for (int c = 0; c < 3; c++) {
                    U[r * 3 + c] = gsl_matrix_get(cov, (size_t)r, (size_t)c);
                    V[r * 3 + c] = gsl_matrix_get(v, (size_t)r, (size_t)c);
                }
            double detU = U[0] * (U[4] * U[8] - U[5] * U[7]) - U[1] * (U[3] * U[8] - U[5] * U[6]) + U[2] * (U[3] * U[7] - U[4] * U[6]);
            double detV = V[0] * (V[4] * V[8] - V[5] * V[7]) - V[1] * (V[3] * V[8] - V[5] * V[6]) + V[2] * (V[3] * V[7] - V[4] * V[6]);
            double S[3] = {1, 1, detU * detV < 0 ? -1 : 1};
            for (int r = 0; r < 3; r++)
                for (int c = 0; c < 3; c++) {
                    double sum = 0;
                    for (int k = 0; k < 3; k++) sum += U[r * 3 + k] * S[k] * V[c * 3 + k];
                    R[r * 3 + c] = sum;
                }
            double trace = 0;
            for (int k = 0; k < 3; k++) trace += gsl_vector_get(sv, (size_t)k) * S[k];
            *scale = trace / var;
            double Rm[3];
            m3_mulv(Rm, R, mx);
            for (int k = 0; k < 3; k++) t[k] = my[k] - *scale * Rm[k];
            rc = 0;
        }
    }
    gsl_matrix_free(cov);
    gsl_matrix_free(v);
    gsl_vector_free(sv);
    gsl_vector_free(work);
    return rc;
}

/* least squares y = A x + t: one linear fit per output coordinate over the columns [1 x y z] */
static int fit_affine(const double (*x)[3], const double (*y)[3], int n, double A[9], double t[3]) {
    gsl_matrix *X = gsl_matrix_alloc((size_t)n, 4), *cov = gsl_matrix_alloc(4, 4);
    gsl_vector *yv = gsl_vector_alloc((size_t)n), *c = gsl_vector_alloc(4);
    gsl_multifit_linear_workspace *work = gsl_multifit_linear_alloc((size_t)n, 4);
    int rc = -1;
    if (X && cov && yv && c && work) {
        for (int i = 0; i < n; i++) {
            gsl_matrix_set(X, (size_t)i, 0, 1.0);
            for (int k = 0; k < 3; k++) gsl_matrix_set(X, (size_t)i, (size_t)k + 1, x[i][k]);
        }
        rc = 0;
        for (int r = 0; r < 3 && !rc; r++) {
            double chisq;
            for (int i = 0; i < n; i++) gsl_vector_set(yv, (size_t)i, y[i][r]);
            if (gsl_multifit_linear(X, yv, c, cov, &chisq, work) != GSL_SUCCESS) rc = -1;
            t[r] = gsl_vector_get(c, 0);
            for (int k = 0; k < 3; k++) A[r * 3 + k] = gsl_vector_get(c, (size_t)k + 1);
        }
    }
    gsl_matrix_free(X);
    gsl_matrix_free(cov);
    gsl_vector_free(yv);
    gsl_vector_free(c);
    gsl_multifit_linear_free(work);
    return rc;
}

/* the interpolating 3D thin-plate spline: [K P; P^T 0] [W; a] = [Y; 0], K_ij = |x_i - x_j| */
static int fit_tps(const double (*x)[3], const double (*y)[3], int n, LandmarkFit *f) {
    size_t N = (size_t)n + 4;
    gsl_matrix *L = gsl_matrix_calloc(N, N);
    gsl_permutation *perm = gsl_permutation_alloc(N);
    gsl_vector *b = gsl_vector_alloc(N), *sol = gsl_vector_alloc(N);
    int rc = -1, sign;
    if (L && perm && b && sol) {
        for (int i = 0; i < n; i++) {
            for (int j = 0; j < n; j++) gsl_matrix_set(L, (size_t)i, (size_t)j, v3_dist(x[i], x[j]));
            gsl_matrix_set(L, (size_t)i, (size_t)n, 1.0);
            gsl_matrix_set(L, (size_t)n, (size_t)i, 1.0);
            for (int k = 0; k < 3; k++) {
                gsl_matrix_set(L, (size_t)i, (size_t)(n + 1 + k), x[i][k]);
                gsl_matrix_set(L, (size_t)(n + 1 + k), (size_t)i, x[i][k]);
            }
        }
        if (gsl_linalg_LU_decomp(L, perm, &sign) == GSL_SUCCESS) {
            rc = 0;
            for (int r = 0; r < 3 && !rc; r++) {
                gsl_vector_set_zero(b);
                for (int i = 0; i < n; i++) gsl_vector_set(b, (size_t)i, y[i][r]);
                if (gsl_linalg_LU_solve(L, perm, b, sol) != GSL_SUCCESS) rc = -1;
                for (int i = 0; i < n; i++) f->warp[i][r] = gsl_vector_get(sol, (size_t)i);
                f->offset[r] = gsl_vector_get(sol, (size_t)n);
                for (int k = 0; k < 3; k++) f->linear[r * 3 + k] = gsl_vector_get(sol, (size_t)(n + 1 + k));
            }
            for (int i = 0; i < n; i++) v3_copy(f->ctrl[i], x[i]);
            f->nwarp = n;
        }
    }
    gsl_matrix_free(L);
    gsl_permutation_free(perm);
    gsl_vector_free(b);
    gsl_vector_free(sol);
    return rc;
}

int landmark_fit(FitKind kind, const double (*src)[3], const double (*dst)[3], int n, LandmarkFit *out,
                 char *err, size_t errsz) {
    memset(out, 0, sizeof *out);
    out->kind = kind;
    if (kind < 0 || kind >= FIT_KIND_COUNT) return snprintf(err, errsz, "unknown fit kind %d", (int)kind), -1;
    int need = landmark_fit_min_points(kind);
    if (n < need)
        return snprintf(err, errsz, "%d landmark%s in common with the template; a %s fit needs at least %d%s", n,
                        n == 1 ? "" : "s", fit_kind_names[kind], need, kind == FIT_SIMILARITY ? ", not collinear" : ", not coplanar"),
               -1;
    if (n > LANDMARK_FIT_MAX) return snprintf(err, errsz, "%d landmarks; at most %d per bone", n, LANDMARK_FIT_MAX), -1;
    int need_3d = kind != FIT_SIMILARITY;
    if (check_points(src, n, need_3d, "template's", err, errsz) || check_points(dst, n, need_3d, "bone's", err, errsz))
        return -1;
    gsl_error_handler_t *old = gsl_set_error_handler_off(); /* errors come back as codes, never abort() */
    int rc = fit_similarity(src, dst, n, &out->sim_scale, out->sim_rotation, out->sim_offset);
    if (!rc && !(out->sim_scale > 0)) rc = -1;
    if (!rc && kind == FIT_SIMILARITY) {
        for (int k = 0; k < 9; k++) out->linear[k] = out->sim_scale * out->sim_rotation[k];
        v3_copy(out->offset, out->sim_offset);
    } else if (!rc && kind == FIT_AFFINE) {
        rc = fit_affine(src, dst, n, out->linear, out->offset);
    } else if (!rc) {
        rc = fit_tps(src, dst, n, out);
    }
    gsl_set_error_handler(old);
    if (rc) return snprintf(err, errsz, "the %s fit failed (singular system)", fit_kind_names[kind]), -1;
    for (int k = 0; k < 9; k++)
        if (!isfinite(out->linear[k])) return snprintf(err, errsz, "the %s fit is not finite", fit_kind_names[kind]), -1;
    return 0;
}

void landmark_fit_apply(const LandmarkFit *f, const double x[3], double y[3]) {
    double r[3];
    m3_mulv(r, f->linear, x);
    v3_add(r, r, f->offset);
    for (int i = 0; i < f->nwarp; i++) v3_madd(r, r, f->warp[i], v3_dist(x, f->ctrl[i]));
    v3_copy(y, r);
}

void landmark_fit_jacobian(const LandmarkFit *f, const double x[3], double J[9]) {
    memcpy(J, f->linear, sizeof f->linear);
    for (int i = 0; i < f->nwarp; i++) {
        double d[3];
        v3_sub(d, x, f->ctrl[i]);
        double r = v3_norm(d);
        if (!(r > 1e-12)) continue; /* |x - c| has no gradient at c: its subgradient 0 */
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) J[a * 3 + b] += f->warp[i][a] * d[b] / r;
    }
}
