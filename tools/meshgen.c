/* elbow_meshgen: writes the shipped bone meshes (humerus, ulna, radius, hand) as OBJ.
 *
 *   elbow_meshgen <outdir> [--rings N] [--segments M]
 *
 * Frame and pose (fixed project conventions): metres; x anterior, y superior, z lateral
 * (RIGHT arm); origin on the elbow flexion axis; reference pose = anatomical position
 * (humerus vertical, elbow extended, forearm hanging and fully supinated).
 *
 * Design: every bone is ONE generalized tube, genus 0 and watertight by construction; the
 * hand is six of them (palm with carpus, four fingers, thumb) with disjoint fields, so that
 * its mesh is six closed shells that never overlap.
 *  - The bone's shape is a signed-distance-like field f(p) < 0 inside, built from a few
 *    primitives (spheres, ellipsoids, tapered capsules, rounded boxes, a z-axis spool for
 *    the trochlea) with smooth unions; joint partners are cut out with a small gap
 *    (ulna minus humerus and radial head, radius minus humerus and ulnar head).
 *  - The field is only used to shape the tube: N horizontal rings (strictly increasing y,
 *    densest near both ends) between two pole vertices at the bone's lowest and highest
 *    points. Ring i has M points c_i + r_ij (cos θ_j, 0, sin θ_j), θ_j = 2πj/M, where c_i
 *    is a point inside the slice and r_ij > 0 is the outermost crossing of f = 0 along the
 *    horizontal ray (the star-shaped hull of the slice).
 *  - Consecutive rings are joined by quads split into two triangles, the ends by triangle
 *    fans to the poles, wound counter-clockwise seen from outside. Since every ring uses
 *    the same directions θ_j with radii > 0, every horizontal section of the surface is
 *    star-shaped about a point: the surface cannot self-intersect.
 * Output is deterministic (no randomness, fixed evaluation order, coordinates rounded
 * to 1 µm before anything is computed from them). Links only libm. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

/* ---- parameters ------------------------------------------------------------------------ */

#define DEFAULT_RINGS 75     /* rings per bone (excluding the two poles) */
#define DEFAULT_SEGMENTS 32  /* points per ring */
#define RING_CLUSTER 0.88    /* 0 = uniform ring spacing in y; ->1 = rings crowd at both ends */
#define GRID_N 72            /* slice sampling grid (per axis) for ring centres and extremes */
#define RAY_STEP 0.0002      /* [m] ray-march step for the outermost crossing */
#define R_MIN 0.0002         /* [m] smallest ring radius (slices thinner than this) */
#define JOINT_GAP 0.0012     /* [m] clearance left between articulating bones */
#define CUT_BLEND 0.0008     /* [m] blend radius of the joint cuts */

/* landmarks [m] (project conventions, see meshes/README.md) */
static const double TROCHLEA_C[3] = {0.000, 0.000, -0.010};
static const double CAPITULUM_C[3] = {0.000, 0.000, 0.012};
static const double MED_EPICONDYLE[3] = {0.000, 0.005, -0.035};
static const double LAT_EPICONDYLE[3] = {0.000, 0.005, 0.030};
static const double HUMERAL_HEAD_C[3] = {-0.005, 0.280, -0.008};
static const double HUMERAL_HEAD_R = 0.022;
static const double OLECRANON_TIP[3] = {-0.020, 0.020, -0.010};
static const double CORONOID_TIP[3] = {0.012, -0.010, -0.010};
static const double ULNAR_HEAD_C[3] = {0.000, -0.228, -0.004};
static const double ULNAR_HEAD_R = 0.008;
static const double ULNAR_STYLOID[3] = {-0.004, -0.242, -0.008};
static const double RADIAL_HEAD_C[3] = {0.000, -0.018, 0.012};
static const double RADIAL_HEAD_R = 0.011;
static const double RADIAL_HEAD_HALF_T = 0.004;
static const double RADIAL_TUBEROSITY[3] = {0.006, -0.040, 0.008};
static const double DISTAL_RADIUS_C[3] = {0.000, -0.236, 0.020};
static const double RADIAL_STYLOID[3] = {0.000, -0.250, 0.030};
static const double TROCHLEA_EDGE_R = 0.0105, TROCHLEA_GROOVE_R = 0.0085, TROCHLEA_HALF_W = 0.011;
static const double CAPITULUM_R = 0.010;

/* ---- small vector helpers and field primitives ------------------------------------------ */

typedef struct {
    double x, y, z;
} V3;

static V3 v3(double x, double y, double z) {
    V3 r = {x, y, z};
    return r;
}
static V3 v3a(const double a[3]) { return v3(a[0], a[1], a[2]); }
static V3 sub(V3 a, V3 b) { return v3(a.x - b.x, a.y - b.y, a.z - b.z); }
static double dot(V3 a, V3 b) { return a.x * b.x + a.y * b.y + a.z * b.z; }
static double len(V3 a) { return sqrt(dot(a, a)); }
static double clampd(double x, double lo, double hi) { return x < lo ? lo : (x > hi ? hi : x); }

/* polynomial smooth minimum (union) with blend radius k */
static double smin(double a, double b, double k) {
    double h = fmax(k - fabs(a - b), 0.0) / k;
    return fmin(a, b) - h * h * k * 0.25;
}
static double smax(double a, double b, double k) { return -smin(-a, -b, k); }
/* a minus b (b inflated by gap), softly */
static double cut(double a, double b, double gap) { return smax(a, gap - b, CUT_BLEND); }

static double sd_sphere(V3 p, V3 c, double r) { return len(sub(p, c)) - r; }

/* ellipsoid (bound-corrected approximation of the distance) */
static double sd_ellipsoid(V3 p, V3 c, V3 r) {
    V3 q = sub(p, c);
    V3 a = v3(q.x / r.x, q.y / r.y, q.z / r.z);
    V3 b = v3(q.x / (r.x * r.x), q.y / (r.y * r.y), q.z / (r.z * r.z));
    double k0 = len(a), k1 = len(b);
    if (k1 == 0.0) return -fmin(r.x, fmin(r.y, r.z));
    return k0 * (k0 - 1.0) / k1;
}

/* capsule from a (radius ra) to b (radius rb), radius interpolated along the axis */
static double sd_capsule(V3 p, V3 a, V3 b, double ra, double rb) {
    V3 ba = sub(b, a), pa = sub(p, a);
    double t = clampd(dot(pa, ba) / dot(ba, ba), 0.0, 1.0);
    V3 q = v3(pa.x - t * ba.x, pa.y - t * ba.y, pa.z - t * ba.z);
    return len(q) - (ra + t * (rb - ra));
}

/* box with half extents h, edges rounded by rr (rr < every h) */
static double sd_roundbox(V3 p, V3 c, V3 h, double rr) {
    V3 q = sub(p, c);
    q = v3(fabs(q.x) - (h.x - rr), fabs(q.y) - (h.y - rr), fabs(q.z) - (h.z - rr));
    V3 o = v3(fmax(q.x, 0.0), fmax(q.y, 0.0), fmax(q.z, 0.0));
    return len(o) + fmin(fmax(q.x, fmax(q.y, q.z)), 0.0) - rr;
}

/* cylinder along y: radius r, half height hh, edges rounded by rr */
static double sd_cyl_y(V3 p, V3 c, double r, double hh, double rr) {
    V3 q = sub(p, c);
    double dx = sqrt(q.x * q.x + q.z * q.z) - (r - rr), dy = fabs(q.y) - (hh - rr);
    double ox = fmax(dx, 0.0), oy = fmax(dy, 0.0);
    return sqrt(ox * ox + oy * oy) + fmin(fmax(dx, dy), 0.0) - rr;
}

/* spool (lathe about the z axis through c): radius r_groove at the middle rising
 * quadratically to r_edge at z = c.z +- hw, flat ends, edges softened */
static double sd_spool_z(V3 p, V3 c, double hw, double r_edge, double r_groove) {
    V3 q = sub(p, c);
    double u = clampd(q.z / hw, -1.0, 1.0);
    double R = r_groove + (r_edge - r_groove) * u * u;
    return smax(sqrt(q.x * q.x + q.y * q.y) - R, fabs(q.z) - hw, 0.003);
}

/* ---- the bones ----------------------------------------------------------------------- */

static double f_humerus(V3 p) {
    double d = sd_spool_z(p, v3a(TROCHLEA_C), TROCHLEA_HALF_W, TROCHLEA_EDGE_R, TROCHLEA_GROOVE_R);
    d = smin(d, sd_sphere(p, v3a(CAPITULUM_C), CAPITULUM_R), 0.003);
    /* flat supracondylar plate joining condyles, epicondyles and shaft (thin in x:
     * leaves room for the olecranon behind it) */
    d = smin(d, sd_ellipsoid(p, v3(-0.001, 0.030, -0.003), v3(0.0085, 0.030, 0.024)), 0.006);
    d = smin(d, sd_ellipsoid(p, v3(-0.001, 0.007, -0.029), v3(0.0065, 0.010, 0.0065)), 0.005);
    d = smin(d, sd_ellipsoid(p, v3(0.000, 0.008, 0.025), v3(0.0055, 0.009, 0.0055)), 0.005);
    /* shaft, deltoid tuberosity */
    d = smin(d, sd_capsule(p, v3(0.000, 0.050, -0.002), v3(-0.004, 0.250, -0.006), 0.0090, 0.0115), 0.012);
    d = smin(d, sd_ellipsoid(p, v3(0.004, 0.165, 0.006), v3(0.0060, 0.025, 0.0060)), 0.006);
    /* muscle attachment relief (where scenes/elbow.yaml's paths attach): the lateral
     * supracondylar ridge (brachioradialis), the back of the lateral epicondyle (anconeus),
     * the posterolateral shaft (triceps lateral head), the anterior shaft (brachialis origin,
     * under the biceps) and the anterosuperior head (bicipital groove, biceps long head) */
    d = smin(d, sd_ellipsoid(p, v3(-0.002, 0.060, 0.019), v3(0.0050, 0.030, 0.0060)), 0.006);
    d = smin(d, sd_ellipsoid(p, v3(-0.010, 0.016, 0.022), v3(0.0080, 0.009, 0.0060)), 0.004);
    d = smin(d, sd_ellipsoid(p, v3(-0.007, 0.164, 0.006), v3(0.0060, 0.020, 0.0070)), 0.006);
    d = smin(d, sd_ellipsoid(p, v3(0.010, 0.112, 0.001), v3(0.0060, 0.025, 0.0090)), 0.008);
    d = smin(d, sd_ellipsoid(p, v3(0.008, 0.293, 0.008), v3(0.0070, 0.008, 0.0070)), 0.005);
    /* head, greater and lesser tubercles */
    d = smin(d, sd_sphere(p, v3a(HUMERAL_HEAD_C), HUMERAL_HEAD_R), 0.010);
    d = smin(d, sd_ellipsoid(p, v3(0.004, 0.270, 0.010), v3(0.011, 0.018, 0.010)), 0.006);
    d = smin(d, sd_ellipsoid(p, v3(0.013, 0.262, -0.002), v3(0.006, 0.010, 0.006)), 0.005);
    return d;
}

/* radial head and neck (the part the ulna's radial notch fits around) */
static double f_radius_proximal_raw(V3 p) {
    double d = sd_cyl_y(p, v3a(RADIAL_HEAD_C), RADIAL_HEAD_R, RADIAL_HEAD_HALF_T, 0.0018);
    /* shallow fovea under the capitulum */
    d = smax(d, 0.0135 - len(sub(p, v3(RADIAL_HEAD_C[0], RADIAL_HEAD_C[1] + 0.016, RADIAL_HEAD_C[2]))), 0.0008);
    d = smin(d, sd_capsule(p, v3(0.000, -0.020, 0.012), v3(0.002, -0.042, 0.011), 0.0065, 0.0068), 0.002);
    return d;
}

/* ulnar head and styloid (the part the radius's ulnar notch fits around) */
static double f_ulna_distal_raw(V3 p) {
    double d = sd_sphere(p, v3a(ULNAR_HEAD_C), ULNAR_HEAD_R);
    d = smin(d, sd_capsule(p, v3(-0.003, -0.229, -0.008), v3(ULNAR_STYLOID[0], ULNAR_STYLOID[1] + 0.0022,
                                                             ULNAR_STYLOID[2]), 0.0028, 0.0022), 0.003);
    return d;
}

static double f_ulna(V3 p) {
    /* olecranon, coronoid, proximal body */
    double d = sd_ellipsoid(p, v3(-0.018, 0.004, -0.010), v3(0.0085, 0.017, 0.0095));
    d = smin(d, sd_ellipsoid(p, v3(0.004, -0.0175, -0.009), v3(0.0085, 0.0075, 0.0090)), 0.005);
    d = smin(d, sd_ellipsoid(p, v3(-0.008, -0.022, -0.008), v3(0.0120, 0.018, 0.0100)), 0.006);
    /* ulnar tuberosity below the coronoid (brachialis, bicipital aponeurosis, pronator teres) */
    d = smin(d, sd_ellipsoid(p, v3(0.006, -0.040, -0.011), v3(0.0050, 0.009, 0.0050)), 0.004);
    /* shaft to the head */
    d = smin(d, sd_capsule(p, v3(-0.006, -0.030, -0.008), v3(-0.001, -0.218, -0.004), 0.0085, 0.0050), 0.010);
    d = smin(d, f_ulna_distal_raw(p), 0.006);
    /* trochlear notch and radial notch */
    d = cut(d, f_humerus(p), JOINT_GAP);
    d = cut(d, f_radius_proximal_raw(p), JOINT_GAP);
    return d;
}

static double f_radius(V3 p) {
    double d = f_radius_proximal_raw(p);
    d = smin(d, sd_ellipsoid(p, v3a(RADIAL_TUBEROSITY), v3(0.0045, 0.009, 0.0050)), 0.004);
    /* shaft bowing laterally */
    d = smin(d, sd_capsule(p, v3(0.002, -0.042, 0.011), v3(0.001, -0.125, 0.022), 0.0068, 0.0075), 0.004);
    d = smin(d, sd_capsule(p, v3(0.001, -0.125, 0.022), v3(0.000, -0.215, 0.021), 0.0075, 0.0095), 0.004);
    /* pronator tuberosity, mid-lateral shaft */
    d = smin(d, sd_ellipsoid(p, v3(0.005, -0.118, 0.026), v3(0.0050, 0.015, 0.0050)), 0.004);
    /* distal end and styloid */
    d = smin(d, sd_roundbox(p, v3a(DISTAL_RADIUS_C), v3(0.0100, 0.0110, 0.0140), 0.0050), 0.008);
    d = smin(d, sd_capsule(p, v3(0.000, -0.236, 0.027), v3(RADIAL_STYLOID[0], RADIAL_STYLOID[1] + 0.0025,
                                                          RADIAL_STYLOID[2]), 0.0035, 0.0025), 0.004);
    d = cut(d, f_humerus(p), JOINT_GAP);
    d = cut(d, f_ulna_distal_raw(p), JOINT_GAP);
    return d;
}

/* The hand is six disjoint closed tubes in one mesh: palm (with the carpus), four fingers and
 * the thumb, each cut away from the palm with a gap so that they never overlap (the mesh is a
 * valid closed solid and its volume the sum of theirs). Anatomical position: palm anterior
 * (+x), fingers hanging (-y) and slightly flexed, thumb lateral (+z) and anterior. */
static double f_palm_raw(V3 p) {
    double d = sd_roundbox(p, v3(0.001, -0.269, 0.006), v3(0.013, 0.019, 0.030), 0.010);          /* carpus */
    d = smin(d, sd_roundbox(p, v3(0.002, -0.318, 0.005), v3(0.0135, 0.043, 0.039), 0.011), 0.015); /* palm */
    /* thenar and hypothenar eminences on the palm's face */
    d = smin(d, sd_ellipsoid(p, v3(0.012, -0.305, 0.028), v3(0.008, 0.022, 0.012)), 0.006);
    d = smin(d, sd_ellipsoid(p, v3(0.011, -0.320, -0.024), v3(0.007, 0.026, 0.010)), 0.006);
    /* knuckles (metacarpal heads) along the distal edge */
    static const double kz[4] = {0.031, 0.012, -0.007, -0.024};
    for (int k = 0; k < 4; k++) d = smin(d, sd_sphere(p, v3(0.001, -0.356, kz[k]), 0.0105), 0.006);
    return d;
}

static double f_palm(V3 p) {
    double d = f_palm_raw(p);
    d = cut(d, f_radius(p), JOINT_GAP);
    d = cut(d, f_ulna_distal_raw(p), JOINT_GAP);
    return d;
}

/* finger k (0 index, 1 middle, 2 ring, 3 little): three phalanges with knuckles, flexed a
 * little towards the palm side, cut from the palm */
static double f_finger(V3 p, int k) {
    static const double z[4] = {0.031, 0.012, -0.007, -0.024};
    static const double tip[4] = {-0.431, -0.440, -0.433, -0.417}; /* fingertip heights [m] */
    static const double r0[4] = {0.0085, 0.0088, 0.0083, 0.0074};
    double top = -0.352, L = top - tip[k], r = r0[k];
    V3 a = v3(0.001, top, z[k]);
    V3 j1 = v3(0.004, top - 0.48 * L, z[k] + 0.0006 * (k - 1.5));
    V3 j2 = v3(0.008, top - 0.76 * L, z[k] + 0.0010 * (k - 1.5));
    V3 e = v3(0.012, tip[k] + 0.80 * r, z[k] + 0.0012 * (k - 1.5));
    double d = sd_capsule(p, a, j1, r, 0.93 * r);
    d = smin(d, sd_capsule(p, j1, j2, 0.90 * r, 0.84 * r), 0.002);
    d = smin(d, sd_capsule(p, j2, e, 0.82 * r, 0.80 * r), 0.002);
    d = smin(d, sd_sphere(p, j1, 0.99 * r), 0.002); /* interphalangeal joints */
    d = smin(d, sd_sphere(p, j2, 0.90 * r), 0.002);
    return cut(d, f_palm_raw(p), JOINT_GAP);
}
static double f_finger0(V3 p) { return f_finger(p, 0); }
static double f_finger1(V3 p) { return f_finger(p, 1); }
static double f_finger2(V3 p) { return f_finger(p, 2); }
static double f_finger3(V3 p) { return f_finger(p, 3); }

/* thumb: metacarpal and two phalanges from the lateral carpus, anterolateral and downwards */
static double f_thumb(V3 p) {
    V3 a = v3(0.010, -0.282, 0.036), j1 = v3(0.020, -0.318, 0.046), j2 = v3(0.027, -0.343, 0.050),
       e = v3(0.031, -0.362, 0.051);
    double d = sd_capsule(p, a, j1, 0.0100, 0.0092);
    d = smin(d, sd_capsule(p, j1, j2, 0.0090, 0.0084), 0.002);
    d = smin(d, sd_capsule(p, j2, e, 0.0082, 0.0076), 0.002);
    d = smin(d, sd_sphere(p, j1, 0.0098), 0.002);
    d = cut(d, f_palm_raw(p), JOINT_GAP);
    d = cut(d, f_radius(p), JOINT_GAP);
    return d;
}

/* the whole hand (the diagnostics' shape) */
static double f_hand(V3 p) {
    double d = f_palm(p);
    d = fmin(d, f_thumb(p));
    d = fmin(d, fmin(fmin(f_finger0(p), f_finger1(p)), fmin(f_finger2(p), f_finger3(p))));
    return d;
}

typedef double (*Field)(V3);

typedef struct {
    const char *name;
    Field f;
    double xmin, xmax, zmin, zmax; /* generous x-z box containing every slice */
    double ylo, yhi;               /* generous y range containing the bone */
    double ring_share;             /* this tube's rings and segments: share of the defaults */
} Bone;

/* the meshes (one file each) and the field of each as a whole */
static const Bone BONES[] = {
    {"humerus", f_humerus, -0.040, 0.040, -0.050, 0.045, -0.030, 0.320, 1.0},
    {"ulna", f_ulna, -0.035, 0.030, -0.030, 0.020, -0.260, 0.040, 1.0},
    {"radius", f_radius, -0.025, 0.025, -0.010, 0.045, -0.270, 0.000, 1.0},
    {"hand", f_hand, -0.030, 0.050, -0.045, 0.065, -0.460, -0.240, 1.0},
};
#define NBONES ((int)(sizeof BONES / sizeof BONES[0]))

/* the tubes of each mesh: one for a bone, six for the hand (disjoint fields) */
typedef struct {
    int mesh; /* index into BONES */
    Bone tube;
} Part;

static const Part PARTS[] = {
    {0, {"humerus", f_humerus, -0.040, 0.040, -0.050, 0.045, -0.030, 0.320, 1.0}},
    {1, {"ulna", f_ulna, -0.035, 0.030, -0.030, 0.020, -0.260, 0.040, 1.0}},
    {2, {"radius", f_radius, -0.025, 0.025, -0.010, 0.045, -0.270, 0.000, 1.0}},
    {3, {"palm", f_palm, -0.030, 0.045, -0.045, 0.055, -0.380, -0.240, 0.75}},
    {3, {"thumb", f_thumb, -0.005, 0.050, 0.015, 0.065, -0.380, -0.260, 0.45}},
    {3, {"index", f_finger0, -0.015, 0.030, 0.010, 0.050, -0.450, -0.330, 0.45}},
    {3, {"middle", f_finger1, -0.015, 0.030, -0.010, 0.032, -0.450, -0.330, 0.45}},
    {3, {"ring", f_finger2, -0.015, 0.030, -0.028, 0.013, -0.450, -0.330, 0.45}},
    {3, {"little", f_finger3, -0.015, 0.030, -0.045, -0.004, -0.450, -0.330, 0.45}},
};
#define NPARTS ((int)(sizeof PARTS / sizeof PARTS[0]))

/* ---- slicing ------------------------------------------------------------------------- */

/* minimum of f over the slice at height y: grid search, then pattern search; the argmin
 * (x, z) is returned in *mx, *mz */
static double slice_min(const Bone *b, double y, double *mx, double *mz) {
    double best = HUGE_VAL, bx = 0.0, bz = 0.0;
    double hx = (b->xmax - b->xmin) / (GRID_N - 1), hz = (b->zmax - b->zmin) / (GRID_N - 1);
    for (int i = 0; i < GRID_N; i++)
        for (int k = 0; k < GRID_N; k++) {
            double x = b->xmin + i * hx, z = b->zmin + k * hz;
            double v = b->f(v3(x, y, z));
            if (v < best) {
                best = v;
                bx = x;
                bz = z;
            }
        }
    double s = fmax(hx, hz);
    while (s > 1e-7) {
        int moved = 0;
        static const int dirs[8][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}, {1, 1}, {1, -1}, {-1, 1}, {-1, -1}};
        for (int d = 0; d < 8; d++) {
            double x = bx + dirs[d][0] * s, z = bz + dirs[d][1] * s;
            double v = b->f(v3(x, y, z));
            if (v < best) {
                best = v;
                bx = x;
                bz = z;
                moved = 1;
            }
        }
        if (!moved) s *= 0.5;
    }
    *mx = bx;
    *mz = bz;
    return best;
}

/* highest (dir = +1) or lowest (dir = -1) y where the bone has material, by bisection
 * between y_in (inside) and the bone's box limit */
static double bone_extreme(const Bone *b, double y_in, int dir, double *px, double *pz) {
    double lo = y_in, hi = dir > 0 ? b->yhi : b->ylo, x, z;
    for (int it = 0; it < 50; it++) {
        double mid = 0.5 * (lo + hi);
        if (slice_min(b, mid, &x, &z) < 0.0) lo = mid;
        else hi = mid;
    }
    slice_min(b, lo, px, pz);
    return lo;
}

/* centroid of the inside grid samples of the slice; returns the sample count */
static int slice_centroid(const Bone *b, double y, double *cx, double *cz) {
    double hx = (b->xmax - b->xmin) / (GRID_N - 1), hz = (b->zmax - b->zmin) / (GRID_N - 1);
    double sx = 0.0, sz = 0.0;
    int n = 0;
    for (int i = 0; i < GRID_N; i++)
        for (int k = 0; k < GRID_N; k++) {
            double x = b->xmin + i * hx, z = b->zmin + k * hz;
            if (b->f(v3(x, y, z)) < 0.0) {
                sx += x;
                sz += z;
                n++;
            }
        }
    if (n) {
        *cx = sx / n;
        *cz = sz / n;
    }
    return n;
}

/* outermost crossing of f = 0 along the horizontal ray from (cx, y, cz) in direction (ux, 0, uz) */
static double ray_radius(const Bone *b, double cx, double y, double cz, double ux, double uz) {
    double dx = fmax(fabs(b->xmin - cx), fabs(b->xmax - cx)), dz = fmax(fabs(b->zmin - cz), fabs(b->zmax - cz));
    double rmax = sqrt(dx * dx + dz * dz);
    for (double r = rmax; r > 0.0; r -= RAY_STEP) {
        if (b->f(v3(cx + r * ux, y, cz + r * uz)) < 0.0) {
            double in = r, out = r + RAY_STEP;
            for (int it = 0; it < 30; it++) {
                double mid = 0.5 * (in + out);
                if (b->f(v3(cx + mid * ux, y, cz + mid * uz)) < 0.0) in = mid;
                else out = mid;
            }
            return fmax(0.5 * (in + out), R_MIN);
        }
    }
    return R_MIN;
}

/* ---- tube construction --------------------------------------------------------------- */

typedef struct {
    double *v; /* [nv*3] */
    int *t;    /* [nt*3], 0-based */
    int nv, nt;
    double volume, bmin[3], bmax[3];
} Tube;

static double round_um(double x) {
    double r = round(x * 1e6) / 1e6;
    return r == 0.0 ? 0.0 : r; /* no negative zero */
}

static int build_tube(const Bone *b, int nrings, int nseg, Tube *out) {
    memset(out, 0, sizeof *out);
    /* a point inside: the slice through the middle of the box */
    double ymid = 0.5 * (b->ylo + b->yhi), x, z;
    if (!(slice_min(b, ymid, &x, &z) < 0.0)) {
        fprintf(stderr, "meshgen: %s: no material at y = %g\n", b->name, ymid);
        return 1;
    }
    double pbx, pbz, ptx, ptz;
    double ybot = bone_extreme(b, ymid, -1, &pbx, &pbz);
    double ytop = bone_extreme(b, ymid, +1, &ptx, &ptz);

    double *ry = malloc((size_t)nrings * sizeof *ry), *rcx = malloc((size_t)nrings * sizeof *rcx),
           *rcz = malloc((size_t)nrings * sizeof *rcz), *tmpx = malloc((size_t)nrings * sizeof *tmpx),
           *tmpz = malloc((size_t)nrings * sizeof *tmpz);
    out->nv = nrings * nseg + 2;
    out->nt = 2 * nseg * nrings;
    out->v = malloc((size_t)out->nv * 3 * sizeof *out->v);
    out->t = malloc((size_t)out->nt * 3 * sizeof *out->t);
    if (!ry || !rcx || !rcz || !tmpx || !tmpz || !out->v || !out->t) {
        fprintf(stderr, "meshgen: out of memory\n");
        return 1;
    }
    /* ring heights: y(t) = ybot + L (t - a sin(2πt) / 2π), dense at both ends */
    const double L = ytop - ybot, two_pi = 2.0 * 3.14159265358979323846;
    for (int i = 0; i < nrings; i++) {
        double t = (double)(i + 1) / (nrings + 1);
        ry[i] = round_um(ybot + L * (t - RING_CLUSTER * sin(two_pi * t) / two_pi));
        /* centre: centroid of the inside samples, or the deepest point for tiny slices */
        double mx, mz;
        slice_min(b, ry[i], &mx, &mz);
        rcx[i] = mx;
        rcz[i] = mz;
        double gx, gz;
        if (slice_centroid(b, ry[i], &gx, &gz) >= 8 && b->f(v3(gx, ry[i], gz)) < 0.0) {
            rcx[i] = gx;
            rcz[i] = gz;
        }
    }
    for (int i = 1; i < nrings; i++)
        if (!(ry[i] > ry[i - 1])) {
            fprintf(stderr, "meshgen: %s: rings not strictly increasing in y (too many rings?)\n", b->name);
            return 1;
        }
    /* smooth the centre line (keeps the centres inside the slices) */
    for (int pass = 0; pass < 2; pass++) {
        for (int i = 0; i < nrings; i++) {
            int a = i > 0 ? i - 1 : i, c = i < nrings - 1 ? i + 1 : i;
            tmpx[i] = 0.25 * rcx[a] + 0.5 * rcx[i] + 0.25 * rcx[c];
            tmpz[i] = 0.25 * rcz[a] + 0.5 * rcz[i] + 0.25 * rcz[c];
        }
        for (int i = 0; i < nrings; i++)
            if (b->f(v3(tmpx[i], ry[i], tmpz[i])) < 0.0) {
                rcx[i] = tmpx[i];
                rcz[i] = tmpz[i];
            }
    }

    /* vertices: 0 = bottom pole, 1 + i*nseg + j = ring i point j, last = top pole */
    double *v = out->v;
    v[0] = round_um(pbx);
    v[1] = round_um(ybot);
    v[2] = round_um(pbz);
    for (int i = 0; i < nrings; i++)
        for (int j = 0; j < nseg; j++) {
            double th = two_pi * j / nseg, ux = cos(th), uz = sin(th);
            double r = ray_radius(b, rcx[i], ry[i], rcz[i], ux, uz);
            double *q = &v[3 * (1 + (size_t)i * nseg + j)];
            q[0] = round_um(rcx[i] + r * ux);
            q[1] = ry[i];
            q[2] = round_um(rcz[i] + r * uz);
        }
    double *top = &v[3 * ((size_t)out->nv - 1)];
    top[0] = round_um(ptx);
    top[1] = round_um(ytop);
    top[2] = round_um(ptz);

    /* triangles, counter-clockwise seen from outside */
    int *t = out->t, k = 0;
#define RING_(i, j) (1 + (i) * nseg + ((j) % nseg))
    for (int j = 0; j < nseg; j++) {
        t[k++] = 0;
        t[k++] = RING_(0, j);
        t[k++] = RING_(0, j + 1);
    }
    for (int i = 0; i + 1 < nrings; i++)
        for (int j = 0; j < nseg; j++) {
            int a = RING_(i, j), bb = RING_(i + 1, j), c = RING_(i + 1, j + 1), d = RING_(i, j + 1);
            t[k++] = a;
            t[k++] = bb;
            t[k++] = c;
            t[k++] = a;
            t[k++] = c;
            t[k++] = d;
        }
    for (int j = 0; j < nseg; j++) {
        t[k++] = RING_(nrings - 1, j);
        t[k++] = out->nv - 1;
        t[k++] = RING_(nrings - 1, j + 1);
    }
#undef RING_
    if (k != 3 * out->nt) {
        fprintf(stderr, "meshgen: internal error: %d indices for %d triangles\n", k, out->nt);
        return 1;
    }

    /* volume (divergence theorem) and bounding box from the rounded coordinates */
    double v6 = 0.0;
    for (int f = 0; f < out->nt; f++) {
        const double *a = &v[3 * t[3 * f]], *p1 = &v[3 * t[3 * f + 1]], *p2 = &v[3 * t[3 * f + 2]];
        v6 += a[0] * (p1[1] * p2[2] - p1[2] * p2[1]) - a[1] * (p1[0] * p2[2] - p1[2] * p2[0]) +
              a[2] * (p1[0] * p2[1] - p1[1] * p2[0]);
    }
    out->volume = v6 / 6.0;
    for (int c = 0; c < 3; c++) {
        out->bmin[c] = HUGE_VAL;
        out->bmax[c] = -HUGE_VAL;
    }
    for (int i = 0; i < out->nv; i++)
        for (int c = 0; c < 3; c++) {
            out->bmin[c] = fmin(out->bmin[c], v[3 * i + c]);
            out->bmax[c] = fmax(out->bmax[c], v[3 * i + c]);
        }
    free(ry);
    free(rcx);
    free(rcz);
    free(tmpx);
    free(tmpz);
    if (!(out->volume > 0.0)) {
        fprintf(stderr, "meshgen: %s: signed volume %g is not positive (winding bug)\n", b->name, out->volume);
        return 1;
    }
    return 0;
}

/* moves part's vertices and triangles onto the end of mesh (volumes add, boxes merge) */
static int append_tube(Tube *mesh, Tube *part) {
    if (mesh->nv == 0) {
        *mesh = *part;
        return 0;
    }
    double *v = realloc(mesh->v, (size_t)(mesh->nv + part->nv) * 3 * sizeof *v);
    int *t = v ? realloc(mesh->t, (size_t)(mesh->nt + part->nt) * 3 * sizeof *t) : NULL;
    if (!v || !t) {
        fprintf(stderr, "meshgen: out of memory\n");
        return 1;
    }
    mesh->v = v;
    mesh->t = t;
    memcpy(v + 3 * (size_t)mesh->nv, part->v, (size_t)part->nv * 3 * sizeof *v);
    for (int k = 0; k < 3 * part->nt; k++) t[3 * (size_t)mesh->nt + k] = part->t[k] + mesh->nv;
    mesh->nv += part->nv;
    mesh->nt += part->nt;
    mesh->volume += part->volume;
    for (int c = 0; c < 3; c++) {
        mesh->bmin[c] = fmin(mesh->bmin[c], part->bmin[c]);
        mesh->bmax[c] = fmax(mesh->bmax[c], part->bmax[c]);
    }
    free(part->v);
    free(part->t);
    return 0;
}

static int write_obj(const char *path, const Bone *b, const Tube *m) {
    FILE *fp = fopen(path, "w");
    if (!fp) {
        fprintf(stderr, "meshgen: cannot write '%s': %s\n", path, strerror(errno));
        return 1;
    }
    fprintf(fp, "# elbowsim %s, generated by tools/meshgen.c (elbow_meshgen); do not edit\n", b->name);
    fprintf(fp, "# metres; x anterior, y superior, z lateral (right arm); anatomical reference pose\n");
    fprintf(fp, "# closed surface(s) of genus 0, counter-clockwise faces seen from outside\n");
    fprintf(fp, "# %d vertices, %d triangles\n", m->nv, m->nt);
    fprintf(fp, "o %s\n", b->name);
    for (int i = 0; i < m->nv; i++)
        fprintf(fp, "v %.6f %.6f %.6f\n", m->v[3 * i], m->v[3 * i + 1], m->v[3 * i + 2]);
    for (int f = 0; f < m->nt; f++)
        fprintf(fp, "f %d %d %d\n", m->t[3 * f] + 1, m->t[3 * f + 1] + 1, m->t[3 * f + 2] + 1);
    if (fclose(fp) != 0) {
        fprintf(stderr, "meshgen: error writing '%s'\n", path);
        return 1;
    }
    return 0;
}

static void put_landmark(FILE *fp, const char *name, const double p[3]) {
    fprintf(fp, "landmark %-22s %9.6f %9.6f %9.6f\n", name, p[0], p[1], p[2]);
}

static int parse_int(const char *s, int lo, int hi, int *out) {
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno || end == s || *end || v < lo || v > hi) return 1;
    *out = (int)v;
    return 0;
}

int main(int argc, char **argv) {
    const char *outdir = NULL;
    int nrings = DEFAULT_RINGS, nseg = DEFAULT_SEGMENTS;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--rings") && i + 1 < argc) {
            if (parse_int(argv[++i], 3, 100000, &nrings)) {
                fprintf(stderr, "meshgen: --rings needs an integer in [3, 100000]\n");
                return 2;
            }
        } else if (!strcmp(argv[i], "--segments") && i + 1 < argc) {
            if (parse_int(argv[++i], 3, 100000, &nseg)) {
                fprintf(stderr, "meshgen: --segments needs an integer in [3, 100000]\n");
                return 2;
            }
        } else if (argv[i][0] == '-' || outdir) {
            fprintf(stderr, "usage: elbow_meshgen <outdir> [--rings N] [--segments M]\n");
            return 2;
        } else {
            outdir = argv[i];
        }
    }
    if (!outdir) {
        fprintf(stderr, "usage: elbow_meshgen <outdir> [--rings N] [--segments M]\n");
        return 2;
    }
    if ((long long)nrings * nseg * 2 > 2000000000LL) {
        fprintf(stderr, "meshgen: too many triangles\n");
        return 2;
    }
    if (mkdir(outdir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "meshgen: cannot create '%s': %s\n", outdir, strerror(errno));
        return 1;
    }

    Tube tubes[NBONES];
    memset(tubes, 0, sizeof tubes);
    char path[4096];
    for (int k = 0; k < NPARTS; k++) {
        const Bone *pb = &PARTS[k].tube;
        int nr = (int)lround(nrings * pb->ring_share), ns = (int)lround(nseg * pb->ring_share);
        Tube part;
        if (build_tube(pb, nr < 3 ? 3 : nr, ns < 3 ? 3 : ns, &part)) return 1;
        if (append_tube(&tubes[PARTS[k].mesh], &part)) return 1;
    }
    for (int b = 0; b < NBONES; b++) {
        snprintf(path, sizeof path, "%s/%s.obj", outdir, BONES[b].name);
        if (write_obj(path, &BONES[b], &tubes[b])) return 1;
        printf("%-8s %6d vertices %6d triangles  length %.4f m  volume %.4g m^3\n", BONES[b].name, tubes[b].nv,
               tubes[b].nt, tubes[b].bmax[1] - tubes[b].bmin[1], tubes[b].volume);
    }

    snprintf(path, sizeof path, "%s/landmarks.txt", outdir);
    FILE *fp = fopen(path, "w");
    if (!fp) {
        fprintf(stderr, "meshgen: cannot write '%s': %s\n", path, strerror(errno));
        return 1;
    }
    fprintf(fp, "# elbowsim bone landmarks and mesh statistics, generated by elbow_meshgen; do not edit\n");
    fprintf(fp, "# metres; x anterior, y superior, z lateral (right arm); origin on the elbow flexion axis;\n");
    fprintf(fp, "# reference pose = anatomical position (elbow extended, forearm fully supinated)\n");
    fprintf(fp, "# landmark <name> x y z\n");
    put_landmark(fp, "trochlea_centre", TROCHLEA_C);
    put_landmark(fp, "capitulum_centre", CAPITULUM_C);
    put_landmark(fp, "medial_epicondyle", MED_EPICONDYLE);
    put_landmark(fp, "lateral_epicondyle", LAT_EPICONDYLE);
    put_landmark(fp, "humeral_head_centre", HUMERAL_HEAD_C);
    put_landmark(fp, "olecranon_tip", OLECRANON_TIP);
    put_landmark(fp, "coronoid_tip", CORONOID_TIP);
    put_landmark(fp, "ulnar_head_centre", ULNAR_HEAD_C);
    put_landmark(fp, "ulnar_styloid_tip", ULNAR_STYLOID);
    put_landmark(fp, "radial_head_centre", RADIAL_HEAD_C);
    put_landmark(fp, "radial_tuberosity", RADIAL_TUBEROSITY);
    put_landmark(fp, "distal_radius_centre", DISTAL_RADIUS_C);
    put_landmark(fp, "radial_styloid_tip", RADIAL_STYLOID);
    fprintf(fp, "# radius <name> r   (spherical/cylindrical joint surfaces)\n");
    fprintf(fp, "radius humeral_head %.6f\nradius trochlea_edge %.6f\nradius trochlea_groove %.6f\n", HUMERAL_HEAD_R,
            TROCHLEA_EDGE_R, TROCHLEA_GROOVE_R);
    fprintf(fp, "radius capitulum %.6f\nradius ulnar_head %.6f\nradius radial_head %.6f\n", CAPITULUM_R, ULNAR_HEAD_R,
            RADIAL_HEAD_R);
    fprintf(fp, "# mesh <file> vertices N triangles N length <y extent> volume <m^3> bbox_min x y z bbox_max x y z\n");
    for (int b = 0; b < NBONES; b++) {
        const Tube *m = &tubes[b];
        fprintf(fp, "mesh %s.obj vertices %d triangles %d length %.6f volume %.9g bbox_min %.6f %.6f %.6f "
                    "bbox_max %.6f %.6f %.6f\n",
                BONES[b].name, m->nv, m->nt, m->bmax[1] - m->bmin[1], m->volume, m->bmin[0], m->bmin[1], m->bmin[2],
                m->bmax[0], m->bmax[1], m->bmax[2]);
    }
    /* diagnostics: deepest vertex of each mesh inside another bone's field (~ interpenetration) */
    fprintf(fp, "# penetration <mesh> <into bone> <max depth of a vertex or triangle centroid inside the other bone's shape [m]>\n");
    for (int a = 0; a < NBONES; a++)
        for (int b = 0; b < NBONES; b++) {
            if (a == b) continue;
            double worst = 0.0;
            const Tube *m = &tubes[a];
            for (int f = 0; f < m->nt; f++) { /* corners and centroid of every triangle */
                const double *q0 = &m->v[3 * m->t[3 * f]], *q1 = &m->v[3 * m->t[3 * f + 1]],
                             *q2 = &m->v[3 * m->t[3 * f + 2]];
                V3 g = v3((q0[0] + q1[0] + q2[0]) / 3.0, (q0[1] + q1[1] + q2[1]) / 3.0, (q0[2] + q1[2] + q2[2]) / 3.0);
                worst = fmax(worst, -BONES[b].f(g));
                worst = fmax(worst, -BONES[b].f(v3(q0[0], q0[1], q0[2])));
            }
            fprintf(fp, "penetration %s %s %.6f\n", BONES[a].name, BONES[b].name, worst);
        }
    if (fclose(fp) != 0) {
        fprintf(stderr, "meshgen: error writing '%s'\n", path);
        return 1;
    }
    for (int b = 0; b < NBONES; b++) {
        free(tubes[b].v);
        free(tubes[b].t);
    }
    return 0;
}
