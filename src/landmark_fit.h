/* landmark_fit: a map of 3D space fitted to pairs of corresponding landmarks (template bone ->
 * the user's bone), pure geometry (GSL for the linear algebra, no ODE, no model).
 *
 *   similarity  y = s R x + t, least squares over all pairs (Umeyama 1991, the closed form of
 *               Horn 1987 with scale): >= 3 landmarks, not collinear
 *   affine      y = A x + t, least squares (GSL multifit): >= 4 landmarks, not coplanar
 *   tps         3D thin-plate spline y = A x + t + sum_i w_i |x - c_i| (kernel U(r) = r, the
 *               3D biharmonic spline, Bookstein 1989): interpolates every landmark exactly;
 *               >= 4 landmarks, not coplanar
 *
 * Every fit also carries the similarity fit of the same landmarks (sim_*): it places what can
 * only be moved rigidly and scaled uniformly (a mesh's placement, the reference frame in the
 * world). Units are the caller's (metres in elbowsim). */
#ifndef ELBOW_LANDMARK_FIT_H
#define ELBOW_LANDMARK_FIT_H

#include <stddef.h>

#define LANDMARK_FIT_MAX 32 /* landmarks of one fit */

typedef enum { FIT_SIMILARITY = 0, FIT_AFFINE, FIT_TPS } FitKind;
#define FIT_KIND_COUNT 3
extern const char *const fit_kind_names[FIT_KIND_COUNT]; /* similarity, affine, tps */

typedef struct {
    FitKind kind;
    double linear[9];   /* y = linear x + offset (+ the TPS warp), row-major */
    double offset[3];   /* [m] */
    int nwarp;          /* TPS: number of control points (0 otherwise) */
    double ctrl[LANDMARK_FIT_MAX][3]; /* [m] TPS control points (the template landmarks) */
    double warp[LANDMARK_FIT_MAX][3]; /* TPS kernel weights */
    double sim_scale;        /* similarity fit of the same pairs: y = s R x + t */
    double sim_rotation[9];  /* proper rotation (det +1), row-major */
    double sim_offset[3];    /* [m] */
} LandmarkFit;

/* Fits `kind` to n pairs src[i] -> dst[i] ([n][3]). 0, or non-zero with a message in err:
 * too few pairs, or src or dst collinear (similarity) / coplanar (affine, tps): the spread
 * of the points across their main direction (plane) below 1 % of their extent. */
int landmark_fit(FitKind kind, const double (*src)[3], const double (*dst)[3], int n, LandmarkFit *out,
                 char *err, size_t errsz);
/* y = f(x) */
void landmark_fit_apply(const LandmarkFit *f, const double x[3], double y[3]);
/* the Jacobian dy/dx at x (row-major): maps directions (wrap axes) and sizes (radii) */
void landmark_fit_jacobian(const LandmarkFit *f, const double x[3], double J[9]);
/* the minimum landmarks for a kind (3 similarity, 4 affine and tps) */
int landmark_fit_min_points(FitKind kind);

#endif
