/* Landmarks and registration (issue 14, item 3): the fits recover known transforms; 3D Slicer
 * markups files (.mrk.json, .fcsv, LPS and RAS) parse to the expected points; `register`
 * maps the shipped model onto a transformed copy of its own bones (similarity, affine) with
 * every muscle point within 0.5 mm of the transformed template's, and the copy has the same
 * moment arms (scaled by the copy's scale) within 1 %; bad landmark input gives clear errors. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "landmark_fit.h"
#include "landmarks.h"
#include "model.h"
#include "register.h"
#include "run.h"
#include "scene.h"
#include "test.h"
#include "vec3.h"

/* ------------------------------------------------------------------ the fits --- */

static const double PTS[7][3] = {{0.01, 0.02, -0.03}, {0.2, -0.01, 0.05}, {-0.04, 0.3, 0.02}, {0.05, 0.07, 0.25},
                                 {-0.1, -0.2, 0.1},   {0.15, 0.12, -0.08}, {0.0, -0.05, -0.12}};

static void rot(double R[9]) { m3_from_xyz_body(R, DEG2RAD(25), DEG2RAD(-40), DEG2RAD(70)); }

static int test_fit_similarity_recovers(void) {
    double R[9], t[3] = {0.3, -0.2, 0.1}, s = 1.23, dst[7][3];
    rot(R);
    for (int i = 0; i < 7; i++) {
        m3_mulv(dst[i], R, PTS[i]);
        v3_scale(dst[i], dst[i], s);
        v3_add(dst[i], dst[i], t);
    }
    LandmarkFit f;
    char e[256];
    ENSURE(landmark_fit(FIT_SIMILARITY, PTS, (const double (*)[3])dst, 7, &f, e, sizeof e) == 0);
    ENSURE_NEAR(f.sim_scale, s, 1e-12);
    for (int k = 0; k < 9; k++) ENSURE_NEAR(f.linear[k], s * R[k], 1e-12);
    for (int k = 0; k < 3; k++) ENSURE_NEAR(f.offset[k], t[k], 1e-12);
    return 0;
}

static void affine(double A[9], double t[3]) {
    const double S[9] = {1.3, 0.1, 0.0, -0.05, 0.8, 0.2, 0.0, 0.15, 1.1}; /* stretch and shear */
    double R[9];
    rot(R);
    m3_mul(A, R, S);
    v3_set(t, -0.05, 0.4, 0.02);
}

static int test_fit_affine_recovers(void) {
    double A[9], t[3], dst[7][3];
    affine(A, t);
    for (int i = 0; i < 7; i++) {
        m3_mulv(dst[i], A, PTS[i]);
        v3_add(dst[i], dst[i], t);
    }
    LandmarkFit f;
    char e[256];
    ENSURE(landmark_fit(FIT_AFFINE, PTS, (const double (*)[3])dst, 7, &f, e, sizeof e) == 0);
    for (int k = 0; k < 9; k++) ENSURE_NEAR(f.linear[k], A[k], 1e-10);
    for (int k = 0; k < 3; k++) ENSURE_NEAR(f.offset[k], t[k], 1e-10);
    /* the similarity fit of affine data leaves residuals; the affine one none */
    double y[3], worst = 0;
    for (int i = 0; i < 7; i++) {
        landmark_fit_apply(&f, PTS[i], y);
        worst = fmax(worst, v3_dist(y, dst[i]));
    }
    ENSURE(worst < 1e-10);
    ENSURE(landmark_fit(FIT_SIMILARITY, PTS, (const double (*)[3])dst, 7, &f, e, sizeof e) == 0);
    worst = 0;
    for (int i = 0; i < 7; i++) {
        landmark_fit_apply(&f, PTS[i], y);
        worst = fmax(worst, v3_dist(y, dst[i]));
    }
    ENSURE(worst > 1e-3);
    return 0;
}

static int test_fit_tps_interpolates(void) {
    double dst[7][3], A[9], t[3];
    affine(A, t);
    for (int i = 0; i < 7; i++) {
        m3_mulv(dst[i], A, PTS[i]);
        v3_add(dst[i], dst[i], t);
        dst[i][0] += 0.01 * sin(7.0 * i); /* a bend no affine map makes */
    }
    LandmarkFit f;
    char e[256];
    ENSURE(landmark_fit(FIT_TPS, PTS, (const double (*)[3])dst, 7, &f, e, sizeof e) == 0);
    for (int i = 0; i < 7; i++) {
        double y[3];
        landmark_fit_apply(&f, PTS[i], y);
        ENSURE(v3_dist(y, dst[i]) < 1e-9);
    }
    /* the Jacobian matches finite differences away from the control points */
    const double x[3] = {0.03, 0.05, 0.04};
    double J[9];
    landmark_fit_jacobian(&f, x, J);
    for (int c = 0; c < 3; c++) {
        double xp[3], xm[3], yp[3], ym[3], h = 1e-6;
        v3_copy(xp, x), v3_copy(xm, x);
        xp[c] += h, xm[c] -= h;
        landmark_fit_apply(&f, xp, yp);
        landmark_fit_apply(&f, xm, ym);
        for (int r = 0; r < 3; r++) ENSURE_NEAR(J[r * 3 + c], (yp[r] - ym[r]) / (2 * h), 1e-6);
    }
    return 0;
}

static int test_fit_degenerate_refused(void) {
    const double line[4][3] = {{0, 0, 0}, {0, 0.1, 0}, {0, 0.2, 0.0001}, {0, 0.3, 0}};
    const double plane[5][3] = {{0, 0, 0}, {0.1, 0, 0}, {0, 0.2, 0}, {0.1, 0.3, 0}, {0.05, 0.1, 0.0002}};
    LandmarkFit f;
    char e[512];
    ENSURE(landmark_fit(FIT_SIMILARITY, line, line, 4, &f, e, sizeof e) != 0);
    ENSURE(strstr(e, "collinear"));
    ENSURE(landmark_fit(FIT_SIMILARITY, plane, plane, 5, &f, e, sizeof e) == 0); /* plane is fine */
    ENSURE(landmark_fit(FIT_AFFINE, plane, plane, 5, &f, e, sizeof e) != 0);
    ENSURE(strstr(e, "coplanar"));
    ENSURE(landmark_fit(FIT_SIMILARITY, plane, plane, 2, &f, e, sizeof e) != 0);
    ENSURE(strstr(e, "at least 3"));
    ENSURE(landmark_fit(FIT_TPS, PTS, PTS, 3, &f, e, sizeof e) != 0);
    ENSURE(strstr(e, "at least 4"));
    return 0;
}

/* ----------------------------------------------------------- Slicer files --- */

static const LandmarkDef *find(const LandmarkDef *l, int n, const char *name) {
    for (int i = 0; i < n; i++)
        if (!strcmp(l[i].name, name)) return &l[i];
    return NULL;
}

static int expect_point(const LandmarkDef *l, int n, const char *name, double x, double y, double z) {
    const LandmarkDef *p = find(l, n, name);
    if (!p) {
        fprintf(stderr, "landmark %s not read\n", name);
        return 1;
    }
    ENSURE_NEAR(p->file_point[0], x, 1e-12);
    ENSURE_NEAR(p->file_point[1], y, 1e-12);
    ENSURE_NEAR(p->file_point[2], z, 1e-12);
    return 0;
}

static int test_slicer_files_parse(void) {
    LandmarkDef l[ELBOW_MAX_LANDMARKS];
    int n;
    ElbowError err = {0, ""};
    /* an LPS .fcsv read into an RAS mesh frame: x and y change sign */
    ENSURE(landmarks_read_file("tests/landmarks/humerus_lps.fcsv", MESH_COORDS_RAS, l, ELBOW_MAX_LANDMARKS, &n, &err) == 0);
    ENSURE(n == 6);
    ENSURE(!expect_point(l, n, "humeral_head_centre", -5, 280, -8));
    ENSURE(!expect_point(l, n, "medial_epicondyle", 0, 5, -35)); /* its quoted description has a comma */
    ENSURE(!expect_point(l, n, "lesser_tubercle", 19, 262, -2));
    ENSURE(strstr(find(l, n, "medial_epicondyle")->where, "humerus_lps.fcsv:6:"));
    /* ... and into an LPS mesh frame: as written */
    ENSURE(landmarks_read_file("tests/landmarks/humerus_lps.fcsv", MESH_COORDS_LPS, l, ELBOW_MAX_LANDMARKS, &n, &err) == 0);
    ENSURE(!expect_point(l, n, "humeral_head_centre", 5, -280, -8));
    /* the legacy numeric system (0 = RAS) */
    ENSURE(landmarks_read_file("tests/landmarks/humerus_legacy_ras.fcsv", MESH_COORDS_RAS, l, ELBOW_MAX_LANDMARKS, &n, &err) == 0);
    ENSURE(n == 6);
    ENSURE(!expect_point(l, n, "humeral_head_centre", -5, 280, -8));
    /* Slicer 5 markups JSON, LPS, with a point whose position is missing (skipped) */
    ENSURE(landmarks_read_file("tests/landmarks/radius.mrk.json", MESH_COORDS_RAS, l, ELBOW_MAX_LANDMARKS, &n, &err) == 0);
    ENSURE(n == 5);
    ENSURE(!expect_point(l, n, "radial_tuberosity", 6, -40, 8));
    ENSURE(!expect_point(l, n, "ulnar_notch_centre", 0, -228, 5.2));
    ENSURE(find(l, n, "F-6") == NULL);
    /* RAS markups JSON into RAS: unchanged */
    ENSURE(landmarks_read_file("tests/landmarks/ulna_ras.mrk.json", MESH_COORDS_RAS, l, ELBOW_MAX_LANDMARKS, &n, &err) == 0);
    ENSURE(n == 6);
    ENSURE(!expect_point(l, n, "ulnar_styloid_tip", -4, -242, -8));
    ENSURE(strstr(find(l, n, "coronoid_tip")->where, "ulna_ras.mrk.json:4:"));
    return 0;
}

static int expect_error(const char *path, const char *where, const char *what) {
    LandmarkDef l[ELBOW_MAX_LANDMARKS];
    int n;
    ElbowError err = {0, ""};
    int rc = landmarks_read_file(path, MESH_COORDS_LPS, l, ELBOW_MAX_LANDMARKS, &n, &err);
    if (rc != ELBOW_EXIT_SCENE || !strstr(err.msg, where) || !strstr(err.msg, what)) {
        fprintf(stderr, "%s: rc %d, message '%s' (expected '%s' and '%s')\n", path, rc, err.msg, where, what);
        return 1;
    }
    return 0;
}

static int test_bad_landmark_files(void) {
    ENSURE(!expect_error("tests/landmarks/bad_no_position.mrk.json", "bad_no_position.mrk.json:3:", "position"));
    ENSURE(!expect_error("tests/landmarks/bad_number.fcsv", "bad_number.fcsv:5:", "finite number"));
    ENSURE(!expect_error("tests/landmarks/bad_system.fcsv", "bad_system.fcsv:2:", "LPS or RAS"));
    ENSURE(!expect_error("tests/landmarks/bad_syntax.mrk.json", "bad_syntax.mrk.json:", ""));
    ENSURE(!expect_error("tests/landmarks/none.fcsv", "none.fcsv", "not found"));
    ENSURE(!expect_error("meshes/landmarks.txt", "landmarks.txt", "unknown landmark file type"));
    return 0;
}

/* ------------------------------------------------------------- registration --- */

static char tmpdir[256];

static int make_tmpdir(void) {
    snprintf(tmpdir, sizeof tmpdir, "/tmp/elbow_register_XXXXXX");
    return mkdtemp(tmpdir) ? 0 : 1;
}

static void cleanup(void) {
    char cmd[512];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    if (system(cmd) != 0) fprintf(stderr, "could not remove %s\n", tmpdir);
}

/* y = A x + t in metres; files in millimetres */
typedef struct {
    double A[9], t[3];
} Xform;

static void xf_apply(const Xform *x, const double p[3], double y[3]) {
    m3_mulv(y, x->A, p);
    v3_add(y, y, x->t);
}

/* the shipped mesh meshes/<bone>.obj transformed, written in mm */
static int write_obj(const char *bone, const Xform *x, const char *out) {
    char in[256];
    snprintf(in, sizeof in, "meshes/%s.obj", bone);
    FILE *f = fopen(in, "r"), *g = fopen(out, "w");
    if (!f || !g) return 1;
    char line[512];
    while (fgets(line, sizeof line, f)) {
        double p[3], y[3];
        if (line[0] == 'v' && line[1] == ' ' && sscanf(line + 2, "%lf %lf %lf", &p[0], &p[1], &p[2]) == 3) {
            xf_apply(x, p, y);
            fprintf(g, "v %.17g %.17g %.17g\n", 1000 * y[0], 1000 * y[1], 1000 * y[2]);
        } else if (line[0] != 'v' || line[1] != 'n') { /* faces etc.; normals dropped (recomputed) */
            fputs(line, g);
        }
    }
    fclose(f);
    return fclose(g) != 0;
}

/* a bones file over transformed copies of the shipped bones: the humerus' landmarks inline,
 * the ulna's as an LPS .fcsv, the radius' as an RAS .mrk.json; the meshes are taken as RAS */
static int write_bones(const ElbowModel *t, const Xform *x, const char *bones) {
    const char *names[3] = {"humerus", "ulna", "radius"};
    FILE *b = fopen(bones, "w");
    if (!b) return 1;
    fprintf(b, "bodies:\n");
    for (int k = 0; k < 3; k++) {
        int bi = model_find_body(t, names[k]);
        const BodyDef *bd = &t->bodies[bi];
        char obj[512], lm[512];
        snprintf(obj, sizeof obj, "%s/%s_mm.obj", tmpdir, names[k]);
        if (write_obj(names[k], x, obj)) return 1;
        fprintf(b, "  %s:\n    mesh: %s_mm.obj\n    scale: 0.001\n    mesh_coordinates: ras\n", names[k], names[k]);
        if (k == 0) {
            fprintf(b, "    landmarks:\n");
            for (int i = 0; i < bd->nlandmarks; i++) {
                double y[3];
                xf_apply(x, bd->landmarks[i].point, y);
                fprintf(b, "      %s: [%.17g, %.17g, %.17g]\n", bd->landmarks[i].name, 1000 * y[0], 1000 * y[1], 1000 * y[2]);
            }
            continue;
        }
        snprintf(lm, sizeof lm, "%s/%s%s", tmpdir, names[k], k == 1 ? ".fcsv" : ".mrk.json");
        FILE *l = fopen(lm, "w");
        if (!l) return 1;
        if (k == 1)
            fprintf(l, "# Markups fiducial file version = 4.13\n# CoordinateSystem = LPS\n"
                       "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\n");
        else
            fprintf(l, "{\"@schema\": \"https://raw.githubusercontent.com/Slicer/Slicer/main/Modules/Loadable/Markups/"
                       "Resources/Schema/markups-schema-v1.0.0.json#\",\n\"markups\": [{\"type\": \"Fiducial\", "
                       "\"coordinateSystem\": \"RAS\", \"controlPoints\": [\n");
        for (int i = 0; i < bd->nlandmarks; i++) {
            double y[3];
            xf_apply(x, bd->landmarks[i].point, y);
            v3_scale(y, y, 1000);
            if (k == 1)
                fprintf(l, "%d,%.17g,%.17g,%.17g,0,0,0,1,1,1,0,%s,,vtkMRMLModelNode4\n", i + 1, -y[0], -y[1], y[2],
                        bd->landmarks[i].name);
            else
                fprintf(l, "    { \"label\": \"%s\", \"position\": [%.17g, %.17g, %.17g] }%s\n", bd->landmarks[i].name, y[0],
                        y[1], y[2], i + 1 < bd->nlandmarks ? "," : "");
        }
        if (k == 2) fprintf(l, "]}]}\n");
        if (fclose(l)) return 1;
        fprintf(b, "    landmarks: %s%s\n", names[k], k == 1 ? ".fcsv" : ".mrk.json");
    }
    return fclose(b) != 0;
}

static int do_register(const char *bones, const char *out, FitKind fit, ElbowError *err) {
    FILE *devnull = fopen("/dev/null", "w");
    RegisterOptions o = {"scenes/elbow.yaml", bones, out, fit, 1, 0.005, devnull};
    int rc = register_scene(&o, err);
    fclose(devnull);
    return rc;
}

/* every muscle point, wrap centre and joint centre of `out` sits at x(template's) */
static int check_mapped(const ElbowModel *t, const ElbowModel *u, const Xform *x, double tol, double *worst_out) {
    double worst = 0;
    ENSURE(t->nmuscles == u->nmuscles);
    for (int i = 0; i < t->nmuscles; i++) {
        const MuscleDef *a = &t->muscles[i], *b = &u->muscles[i];
        ENSURE(a->npoints == b->npoints && a->nwraps == b->nwraps);
        for (int k = 0; k < a->npoints; k++) {
            double y[3];
            xf_apply(x, a->points[k].point, y);
            worst = fmax(worst, v3_dist(y, b->points[k].point));
        }
        for (int k = 0; k < a->nwraps; k++) {
            double y[3];
            xf_apply(x, a->wraps[k].center, y);
            worst = fmax(worst, v3_dist(y, b->wraps[k].center));
        }
    }
    const double *tc[3] = {t->elbow.trochlea, t->elbow.capitulum, t->elbow.druj};
    const double *uc[3] = {u->elbow.trochlea, u->elbow.capitulum, u->elbow.druj};
    for (int c = 0; c < 3; c++) {
        double y[3];
        xf_apply(x, tc[c], y);
        worst = fmax(worst, v3_dist(y, uc[c]));
    }
    *worst_out = worst;
    return worst < tol ? 0 : 1;
}

static int load(const char *path, ElbowModel *m) {
    ElbowError err = {0, ""};
    model_init(m);
    int rc = scene_load(path, NULL, 0, m, &err);
    if (rc) fprintf(stderr, "%s: %s\n", path, err.msg);
    return rc;
}

static int test_register_similarity(void) {
    ENSURE(make_tmpdir() == 0);
    ElbowModel *t = calloc(1, sizeof *t), *u = calloc(1, sizeof *u);
    ENSURE(t && u);
    ENSURE(load("scenes/elbow.yaml", t) == 0);
    Xform x;
    const double s = 0.87;
    rot(x.A);
    for (int k = 0; k < 9; k++) x.A[k] *= s;
    v3_set(x.t, 0.12, -0.31, 0.45);
    char bones[512], out[512];
    snprintf(bones, sizeof bones, "%s/bones.yaml", tmpdir);
    snprintf(out, sizeof out, "%s/my_elbow.yaml", tmpdir);
    ENSURE(write_bones(t, &x, bones) == 0);
    ElbowError err = {0, ""};
    int rc = do_register(bones, out, FIT_SIMILARITY, &err);
    if (rc) fprintf(stderr, "%s\n", err.msg);
    ENSURE(rc == 0);
    ENSURE(load(out, u) == 0);
    double worst;
    ENSURE(!check_mapped(t, u, &x, 0.0005, &worst));
    printf("similarity copy (s %.2f): worst mapped point %.3g mm\n", s, 1000 * worst);
    /* wrap radii scale by s, the forearm is drawn as before */
    ENSURE_NEAR(u->muscles[0].wraps[0].radius, s * t->muscles[0].wraps[0].radius, 1e-9);
    ENSURE_NEAR(u->elbow.mesh_pronation, t->elbow.mesh_pronation, 1e-9);
    /* the arm sits in the world as the template's, scaled about the world origin (the template's
     * reference frame is the world frame): gravity pulls the copy as it pulls the template */
    const double *tc[3] = {t->elbow.trochlea, t->elbow.capitulum, t->elbow.druj};
    const double *uc[3] = {u->elbow.trochlea, u->elbow.capitulum, u->elbow.druj};
    for (int c = 0; c < 3; c++) {
        double wu[3], wt[3];
        m3_mulv(wu, u->elbow.humerus_rotation, uc[c]);
        v3_add(wu, wu, u->elbow.humerus_translation);
        m3_mulv(wt, t->elbow.humerus_rotation, tc[c]);
        v3_add(wt, wt, t->elbow.humerus_translation);
        for (int k = 0; k < 3; k++) ENSURE_NEAR(wu[k], s * wt[k], 1e-9);
    }
    /* a thin-plate spline through exact similarity data is that similarity */
    {
        ElbowModel *ut = calloc(1, sizeof *ut);
        ElbowError et = {0, ""};
        ENSURE(ut && do_register(bones, out, FIT_TPS, &et) == 0);
        ENSURE(load(out, ut) == 0);
        double worst_tps;
        ENSURE(!check_mapped(t, ut, &x, 0.0005, &worst_tps));
        printf("similarity copy, tps fit: worst mapped point %.3g mm\n", 1000 * worst_tps);
        for (int i = 0; i < t->nmuscles; i++)
            for (int k = 0; k < t->muscles[i].nwraps; k++)
                ENSURE_NEAR(ut->muscles[i].wraps[k].radius, s * t->muscles[i].wraps[k].radius, 1e-6);
        model_free(ut), free(ut);
    }
    /* a template with Hill-type muscles: fibre and tendon lengths scale with the paths */
    {
        ElbowModel *th = calloc(1, sizeof *th), *uh = calloc(1, sizeof *uh);
        ENSURE(th && uh && load("scenes/elbow_hill.yaml", th) == 0);
        FILE *devnull = fopen("/dev/null", "w");
        RegisterOptions oh = {"scenes/elbow_hill.yaml", bones, out, FIT_SIMILARITY, 1, 0.005, devnull};
        ElbowError eh = {0, ""};
        ENSURE(register_scene(&oh, &eh) == 0);
        fclose(devnull);
        ENSURE(load(out, uh) == 0);
        for (int i = 0; i < th->nmuscles; i++) {
            ENSURE(th->muscles[i].law == MUSCLE_HILL_FLV && uh->muscles[i].law == MUSCLE_HILL_FLV);
            ENSURE_NEAR(uh->muscles[i].hill_flv.optimal_fiber_length, s * th->muscles[i].hill_flv.optimal_fiber_length, 1e-9);
            ENSURE_NEAR(uh->muscles[i].hill_flv.tendon_slack_length, s * th->muscles[i].hill_flv.tendon_slack_length, 1e-9);
            ENSURE_NEAR(uh->muscles[i].hill_flv.max_isometric_force, th->muscles[i].hill_flv.max_isometric_force, 1e-9);
        }
        model_free(th), model_free(uh), free(th), free(uh);
        ENSURE(do_register(bones, out, FIT_SIMILARITY, &err) == 0);
    }
    /* register refuses to overwrite without --force */
    FILE *devnull = fopen("/dev/null", "w");
    RegisterOptions o = {"scenes/elbow.yaml", bones, out, FIT_SIMILARITY, 0, 0.005, devnull};
    ElbowError e2 = {0, ""};
    ENSURE(register_scene(&o, &e2) == ELBOW_EXIT_OUTPUT);
    ENSURE(strstr(e2.msg, "--force"));
    fclose(devnull);
    model_free(t), model_free(u), free(t), free(u);
    cleanup();
    return 0;
}

static int test_register_affine(void) {
    ENSURE(make_tmpdir() == 0);
    ElbowModel *t = calloc(1, sizeof *t), *u = calloc(1, sizeof *u);
    ENSURE(t && u);
    ENSURE(load("scenes/elbow.yaml", t) == 0);
    Xform x;
    affine(x.A, x.t);
    char bones[512], out[512];
    snprintf(bones, sizeof bones, "%s/bones.yaml", tmpdir);
    snprintf(out, sizeof out, "%s/my_elbow.yaml", tmpdir);
    ENSURE(write_bones(t, &x, bones) == 0);
    ElbowError err = {0, ""};
    int rc = do_register(bones, out, FIT_AFFINE, &err);
    if (rc) fprintf(stderr, "%s\n", err.msg);
    ENSURE(rc == 0);
    ENSURE(load(out, u) == 0);
    double worst;
    ENSURE(!check_mapped(t, u, &x, 0.0005, &worst));
    printf("affine copy: worst mapped point %.3g mm\n", 1000 * worst);
    /* a similarity fit of the same bones cannot follow the shear: it misses by millimetres */
    model_free(u);
    memset(u, 0, sizeof *u);
    err.code = 0;
    ENSURE(do_register(bones, out, FIT_SIMILARITY, &err) == 0);
    ENSURE(load(out, u) == 0);
    rc = check_mapped(t, u, &x, 0.0005, &worst);
    printf("affine copy, similarity fit: worst mapped point %.3g mm\n", 1000 * worst);
    ENSURE(rc != 0 && worst > 0.002);
    model_free(t), model_free(u), free(t), free(u);
    cleanup();
    return 0;
}

/* moment arms of the shipped model and of a rotated, offset, scaled copy */
static int arms_of(const char *scene, int coord, double *q, double *arms, long *rows, int *nm) {
    ElbowModel *m = calloc(1, sizeof *m);
    ElbowError err = {0, ""};
    if (!m) return 1;
    int rc = run_load_model(scene, NULL, 0, m, &err);
    if (!rc) {
        long r = run_moment_arms(m, coord, 5, q, arms, 64, &err);
        if (r < 0) rc = 1;
        *rows = r;
        *nm = m->nmuscles;
    }
    if (rc) fprintf(stderr, "%s: %s\n", scene, err.msg);
    model_free(m);
    free(m);
    return rc;
}

static int test_register_moment_arms(void) {
    ENSURE(make_tmpdir() == 0);
    ElbowModel *t = calloc(1, sizeof *t);
    ENSURE(t && load("scenes/elbow.yaml", t) == 0);
    Xform x;
    const double s = 1.15;
    m3_from_xyz_body(x.A, DEG2RAD(-30), DEG2RAD(50), DEG2RAD(15));
    for (int k = 0; k < 9; k++) x.A[k] *= s;
    v3_set(x.t, -0.2, 0.05, 0.3);
    char bones[512], out[512];
    snprintf(bones, sizeof bones, "%s/bones.yaml", tmpdir);
    snprintf(out, sizeof out, "%s/my_elbow.yaml", tmpdir);
    ENSURE(write_bones(t, &x, bones) == 0);
    model_free(t);
    free(t);
    ElbowError err = {0, ""};
    ENSURE(do_register(bones, out, FIT_SIMILARITY, &err) == 0);
    static double q0[64], a0[64 * 16], q1[64], a1[64 * 16];
    for (int coord = 0; coord < 2; coord++) {
        long r0, r1;
        int n0, n1;
        ENSURE(arms_of("scenes/elbow.yaml", coord, q0, a0, &r0, &n0) == 0);
        ENSURE(arms_of(out, coord, q1, a1, &r1, &n1) == 0);
        ENSURE(r0 == r1 && n0 == n1 && r0 > 5);
        double worst = 0;
        for (int i = 0; i < n0; i++) {
            double peak = 0;
            for (long r = 0; r < r0; r++) peak = fmax(peak, fabs(a0[r * n0 + i]));
            if (peak < 1e-4) continue; /* a muscle that does not act on this coordinate */
            for (long r = 0; r < r0; r++) {
                ENSURE_NEAR(q1[r], q0[r], 1e-12);
                double rel = fabs(a1[r * n0 + i] / s - a0[r * n0 + i]) / peak;
                worst = fmax(worst, rel);
            }
        }
        printf("%s moment arms of the copy (/ s %.2f): worst difference %.3g %% of each muscle's peak\n",
               coord ? "pronation" : "flexion", s, 100 * worst);
        ENSURE(worst < 0.01);
    }
    cleanup();
    return 0;
}

/* ----------------------------------------------------------- bad input --- */

static int register_fails(const char *bones_text, const char *want1, const char *want2) {
    char bones[512], out[512];
    snprintf(bones, sizeof bones, "%s/bad_bones.yaml", tmpdir);
    snprintf(out, sizeof out, "%s/bad_out.yaml", tmpdir);
    FILE *f = fopen(bones, "w");
    if (!f) return 1;
    fputs(bones_text, f);
    fclose(f);
    ElbowError err = {0, ""};
    int rc = do_register(bones, out, FIT_SIMILARITY, &err);
    if (rc != ELBOW_EXIT_SCENE || !strstr(err.msg, want1) || !strstr(err.msg, want2) || access(out, F_OK) == 0) {
        fprintf(stderr, "rc %d, message '%s' (expected '%s', '%s'; no output)\n", rc, err.msg, want1, want2);
        return 1;
    }
    return 0;
}

#define MESH_LINE "    mesh: " ELBOW_SOURCE_DIR "/meshes/%s.obj\n"
static int test_register_bad_input(void) {
    ENSURE(make_tmpdir() == 0);
    char text[4096];
    const char *ok_ulna = "  ulna:\n    mesh: " ELBOW_SOURCE_DIR "/meshes/ulna.obj\n    landmarks: {olecranon_tip: [-0.020, 0.020, -0.010], "
                          "coronoid_tip: [0.012, -0.010, -0.010], ulnar_head_centre: [0.0, -0.228, -0.004]}\n";
    const char *ok_radius = "  radius:\n    mesh: " ELBOW_SOURCE_DIR "/meshes/radius.obj\n    landmarks: {radial_head_centre: [0.0, -0.018, 0.012], "
                            "radial_tuberosity: [0.006, -0.040, 0.008], radial_styloid_tip: [0.0, -0.250, 0.030]}\n";
    /* an unknown landmark name: file:line:col and a suggestion */
    snprintf(text, sizeof text,
             "bodies:\n  humerus:\n    mesh: " ELBOW_SOURCE_DIR "/meshes/humerus.obj\n    landmarks:\n      trochlea_center: [0, 0, -0.01]\n%s%s",
             ok_ulna, ok_radius);
    ENSURE(!register_fails(text, "bad_bones.yaml:5:7: bodies.humerus.landmarks: unknown landmark 'trochlea_center'",
                           "did you mean 'trochlea_centre'"));
    /* collinear landmarks */
    snprintf(text, sizeof text,
             "bodies:\n  humerus:\n    mesh: " ELBOW_SOURCE_DIR "/meshes/humerus.obj\n    landmarks: {trochlea_centre: [0, 0, -0.01], "
             "capitulum_centre: [0, 0, 0.012], medial_epicondyle: [0, 0, -0.035]}\n%s%s",
             ok_ulna, ok_radius);
    ENSURE(!register_fails(text, "bad_bones.yaml:2:3: bodies.humerus.landmarks:", "collinear"));
    /* too few, and no landmarks at all */
    snprintf(text, sizeof text,
             "bodies:\n  humerus:\n    mesh: " ELBOW_SOURCE_DIR "/meshes/humerus.obj\n    landmarks: {trochlea_centre: [0, 0, -0.01], "
             "capitulum_centre: [0, 0, 0.012]}\n%s%s",
             ok_ulna, ok_radius);
    ENSURE(!register_fails(text, "bad_bones.yaml:2:3:", "a similarity fit needs at least 3"));
    snprintf(text, sizeof text, "bodies:\n  humerus:\n    mesh: " ELBOW_SOURCE_DIR "/meshes/humerus.obj\n%s%s", ok_ulna, ok_radius);
    ENSURE(!register_fails(text, "bad_bones.yaml:2:3: bodies.humerus: no landmarks", "trochlea_centre"));
    /* a landmark of another bone */
    snprintf(text, sizeof text,
             "bodies:\n  humerus:\n    mesh: " ELBOW_SOURCE_DIR "/meshes/humerus.obj\n    landmarks: {trochlea_centre: [0, 0, -0.01], "
             "capitulum_centre: [0, 0, 0.012], radial_tuberosity: [0.006, 0.04, 0]}\n%s%s",
             ok_ulna, ok_radius);
    ENSURE(!register_fails(text, "bad_bones.yaml:4:", "the template's humerus has no landmark 'radial_tuberosity'"));
    /* a bone missing, an unknown body */
    snprintf(text, sizeof text, "bodies:\n%s%s", ok_ulna, ok_radius);
    ENSURE(!register_fails(text, "bad_bones.yaml", "'humerus' is missing"));
    snprintf(text, sizeof text, "bodies:\n  humerous:\n    mesh: " ELBOW_SOURCE_DIR "/meshes/humerus.obj\n%s%s", ok_ulna, ok_radius);
    ENSURE(!register_fails(text, "bad_bones.yaml:2:3:", "did you mean 'humerus'"));
    /* a bad landmark file names both places */
    snprintf(text, sizeof text,
             "bodies:\n  humerus:\n    mesh: " ELBOW_SOURCE_DIR "/meshes/humerus.obj\n    landmarks: " ELBOW_SOURCE_DIR
             "/tests/landmarks/bad_number.fcsv\n%s%s",
             ok_ulna, ok_radius);
    ENSURE(!register_fails(text, "bad_bones.yaml:4:16: bodies.humerus.landmarks:", "bad_number.fcsv:5:"));
    cleanup();
    return 0;
}

/* the scene checks: a landmark on the wrong bone is an error, a joint centre far from its
 * landmark a warning; the shipped model is quiet */
static int test_scene_landmark_checks(void) {
    ElbowModel *m = calloc(1, sizeof *m);
    ENSURE(m && load("scenes/elbow.yaml", m) == 0);
    ENSURE(m->nwarnings == 0);
    ENSURE(m->bodies[model_find_body(m, "humerus")].nlandmarks == 6);
    /* the scene's landmarks are meshes/landmarks.txt's (the generator's) wherever it names them */
    FILE *f = fopen("meshes/landmarks.txt", "r");
    ENSURE(f);
    char line[256], name[64];
    int same = 0;
    while (fgets(line, sizeof line, f)) {
        double p[3];
        if (sscanf(line, "landmark %63s %lf %lf %lf", name, &p[0], &p[1], &p[2]) != 4) continue;
        for (int b = 0; b < m->nbodies; b++)
            for (int k = 0; k < m->bodies[b].nlandmarks; k++)
                if (!strcmp(m->bodies[b].landmarks[k].name, name)) {
                    if (v3_dist(m->bodies[b].landmarks[k].point, p) > 1e-9)
                        fprintf(stderr, "%s: scene %g %g %g, meshes/landmarks.txt %g %g %g\n", name,
                                m->bodies[b].landmarks[k].point[0], m->bodies[b].landmarks[k].point[1],
                                m->bodies[b].landmarks[k].point[2], p[0], p[1], p[2]);
                    ENSURE(v3_dist(m->bodies[b].landmarks[k].point, p) <= 1e-9);
                    same++;
                }
    }
    fclose(f);
    ENSURE(same == 13);
    model_free(m);
    model_init(m);
    const char *over[1] = {"model.elbow.druj=[0.0, -0.228, 0.004]"};
    ElbowError err = {0, ""};
    ENSURE(scene_load("scenes/elbow.yaml", over, 1, m, &err) == 0);
    ENSURE(m->nwarnings == 1 && strstr(m->warnings[0], "druj is 8.0 mm from the ulna's landmark ulnar_head_centre"));
    model_free(m);
    model_init(m);
    const char *over2[1] = {"model.bodies.ulna.landmarks.radial_styloid_tip=[0, -0.25, 0.03]"};
    ENSURE(scene_load("scenes/elbow.yaml", over2, 1, m, &err) == ELBOW_EXIT_SCENE);
    ENSURE(strstr(err.msg, "'radial_styloid_tip' is a landmark of the radius, but body 'ulna' is the ulna"));
    model_free(m);
    free(m);
    return 0;
}

TEST_MAIN(test_fit_similarity_recovers, test_fit_affine_recovers, test_fit_tps_interpolates, test_fit_degenerate_refused,
          test_slicer_files_parse, test_bad_landmark_files, test_register_similarity, test_register_affine,
          test_register_moment_arms, test_register_bad_input, test_scene_landmark_checks)
