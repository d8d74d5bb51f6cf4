/* test_mesh: mesh loading and solid checks (src/mesh.c), mass properties (src/massprops.c)
 * against closed forms, and the shipped bone meshes (meshes/, from tools/meshgen.c).
 * Test meshes are written at run time into a mkdtemp directory under /tmp, removed at exit.
 * Runs from the repository root (CTest WORKING_DIRECTORY). */
#define _POSIX_C_SOURCE 200809L

#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <ode/ode.h>

#include "massprops.h"
#include <ode/ode.h>
#include "mesh.h"
#include "run.h"
#include "test.h"
#include "vec3.h"

/* ---- temp files ---------------------------------------------------------------------- */

static char g_dir[64];
static char g_files[64][128];
static int g_nfiles;

static void cleanup_tmp(void) {
    for (int i = 0; i < g_nfiles; i++) unlink(g_files[i]);
    if (g_dir[0]) rmdir(g_dir);
}

/* full path of a new temp file named name (registered for removal at exit) */
static const char *tmp_path(const char *name) {
    if (!g_dir[0]) {
        strcpy(g_dir, "/tmp/elbow_test_mesh_XXXXXX");
        if (!mkdtemp(g_dir)) {
            perror("mkdtemp");
            exit(2);
        }
        atexit(cleanup_tmp);
    }
    if (g_nfiles >= 64) exit(2);
    snprintf(g_files[g_nfiles], sizeof g_files[0], "%s/%s", g_dir, name);
    return g_files[g_nfiles++];
}

/* writes an OBJ (0-based triangles in tri); returns 0 on success */
static int write_obj(const char *path, const double *v, int nv, const int *tri, int nt) {
    FILE *fp = fopen(path, "w");
    if (!fp) return 1;
    for (int i = 0; i < nv; i++) fprintf(fp, "v %.17g %.17g %.17g\n", v[3 * i], v[3 * i + 1], v[3 * i + 2]);
    for (int t = 0; t < nt; t++) fprintf(fp, "f %d %d %d\n", tri[3 * t] + 1, tri[3 * t + 1] + 1, tri[3 * t + 2] + 1);
    return fclose(fp) != 0;
}

/* ---- test solids --------------------------------------------------------------------- */

/* box a x b x c centred at the origin, times s: 8 vertices, 12 CCW triangles */
static void make_box(double a, double b, double c, double s, double v[24], int tri[36]) {
    for (int i = 0; i < 8; i++) {
        v[3 * i + 0] = s * ((i & 1) ? 0.5 * a : -0.5 * a);
        v[3 * i + 1] = s * ((i & 2) ? 0.5 * b : -0.5 * b);
        v[3 * i + 2] = s * ((i & 4) ? 0.5 * c : -0.5 * c);
    }
    static const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    for (int q = 0; q < 6; q++) {
        int *t = &tri[6 * q];
        t[0] = quads[q][0]; t[1] = quads[q][1]; t[2] = quads[q][2];
        t[3] = quads[q][0]; t[4] = quads[q][2]; t[5] = quads[q][3];
    }
}

#define PRISM_N 64
#define PRISM_NV (2 * PRISM_N + 2)
#define PRISM_NT (4 * PRISM_N)
/* regular n-gon prism, circumradius r, along y from -L/2 to L/2; cap centres 0 and nv-1.
 * Triangles: bottom fan, sides, top fan (the top fan is the last PRISM_N triangles). */
static void make_prism(double r, double L, double v[3 * PRISM_NV], int tri[3 * PRISM_NT]) {
    v[0] = 0; v[1] = -0.5 * L; v[2] = 0;
    for (int i = 0; i < 2; i++)
        for (int j = 0; j < PRISM_N; j++) {
            double th = 2.0 * ELBOW_PI * j / PRISM_N;
            double *q = &v[3 * (1 + i * PRISM_N + j)];
            q[0] = r * cos(th);
            q[1] = i ? 0.5 * L : -0.5 * L;
            q[2] = r * sin(th);
        }
    double *top = &v[3 * (PRISM_NV - 1)];
    top[0] = 0; top[1] = 0.5 * L; top[2] = 0;
    int k = 0;
#define R_(i, j) (1 + (i) * PRISM_N + ((j) % PRISM_N))
    for (int j = 0; j < PRISM_N; j++) { tri[k++] = 0; tri[k++] = R_(0, j); tri[k++] = R_(0, j + 1); }
    for (int j = 0; j < PRISM_N; j++) {
        tri[k++] = R_(0, j); tri[k++] = R_(1, j); tri[k++] = R_(1, j + 1);
        tri[k++] = R_(0, j); tri[k++] = R_(1, j + 1); tri[k++] = R_(0, j + 1);
    }
    for (int j = 0; j < PRISM_N; j++) { tri[k++] = R_(1, j); tri[k++] = PRISM_NV - 1; tri[k++] = R_(1, j + 1); }
#undef R_
}

/* largest |entry| of an inertia 6-vector's diagonal */
static double max_moment(const double I[6]) { return fmax(fabs(I[0]), fmax(fabs(I[1]), fabs(I[2]))); }

/* R D R^T as a 6-vector (Ixx Iyy Izz Ixy Ixz Iyz) for D = diag(d) */
static void rotate_diag(const double R[9], const double d[3], double out[6]) {
    double A[9];
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) {
            double s = 0.0;
            for (int k = 0; k < 3; k++) s += R[3 * i + k] * d[k] * R[3 * j + k];
            A[3 * i + j] = s;
        }
    out[0] = A[0]; out[1] = A[4]; out[2] = A[8]; out[3] = A[1]; out[4] = A[2]; out[5] = A[5];
}

static const double BOX_A = 0.25, BOX_B = 0.125, BOX_C = 0.5; /* exact in float (assimp) */
static const double DENSITY = 1100.0;
/* ODE 0.16's dMassSetTrimesh works on single-precision copies of the vertices (OPCODE):
 * a box whose rotated vertices are not float-exact comes out ~5e-8 light (an axis-aligned
 * float-exact one is exact). Mass against a closed form is therefore held to 2e-7, not 1e-9;
 * comparisons that do not go through ODE keep 1e-9 or tighter. */
#define ODE_MASS_REL 2e-7

static MeshPlacement test_placement(void) {
    MeshPlacement pl = mesh_placement_default();
    v3_set(pl.translation, 0.1, 0.05, 0.02);
    v3_set(pl.rotation_deg, 10.0, 20.0, 30.0);
    return pl;
}

/* ---- 1. placed box against the closed form ------------------------------------------- */

static int test_box_closed_form(void) {
    dInitODE2(0);
    double v[24];
    int tri[36];
    make_box(BOX_A, BOX_B, BOX_C, 1.0, v, tri);
    const char *path = tmp_path("box.obj");
    ENSURE(write_obj(path, v, 8, tri, 12) == 0);
    MeshPlacement pl = test_placement();
    Mesh m;
    char err[512];
    ENSURE(mesh_load(path, &pl, &m, err, sizeof err) == 0);
    ENSURE(m.nvertices == 8 && m.ntriangles == 12);
    ENSURE(mesh_check_solid(&m, err, sizeof err) == 0);
    ENSURE_REL(mesh_signed_volume(&m), BOX_A * BOX_B * BOX_C, 1e-12);
    MassProps p;
    ENSURE(massprops_from_mesh(&m, DENSITY, &p, err, sizeof err) == 0);
    double mass = DENSITY * BOX_A * BOX_B * BOX_C;
    ENSURE_REL(p.mass, mass, ODE_MASS_REL);
    for (int k = 0; k < 3; k++) ENSURE_NEAR(p.com[k], pl.translation[k], 1e-9);
    double R[9], d[3] = {mass * (BOX_B * BOX_B + BOX_C * BOX_C) / 12.0, mass * (BOX_A * BOX_A + BOX_C * BOX_C) / 12.0,
                         mass * (BOX_A * BOX_A + BOX_B * BOX_B) / 12.0};
    m3_from_xyz_body(R, DEG2RAD(pl.rotation_deg[0]), DEG2RAD(pl.rotation_deg[1]), DEG2RAD(pl.rotation_deg[2]));
    double I[6];
    rotate_diag(R, d, I);
    double tol = 1e-6 * max_moment(I);
    for (int k = 0; k < 6; k++) ENSURE_NEAR(p.inertia[k], I[k], tol);
    ENSURE(fabs(I[3]) > 100.0 * tol && fabs(I[4]) > 100.0 * tol && fabs(I[5]) > 100.0 * tol); /* really rotated */
    /* principal moments are the box's, whatever the rotation */
    double e[3];
    massprops_principal(&p, e);
    double ds[3] = {d[0], d[1], d[2]};
    for (int i = 0; i < 2; i++)
        for (int j = i + 1; j < 3; j++)
            if (ds[j] < ds[i]) { double t = ds[i]; ds[i] = ds[j]; ds[j] = t; }
    for (int k = 0; k < 3; k++) ENSURE_NEAR(e[k], ds[k], tol);
    /* the dMass handed to ODE carries the same numbers */
    dMass dm;
    massprops_to_dmass(&p, &dm);
    ENSURE_NEAR(dm.I[1], I[3], tol);
    ENSURE_NEAR(dm.I[2], I[4], tol);
    ENSURE_NEAR(dm.I[6], I[5], tol);
    mesh_free(&m);
    dCloseODE();
    return 0;
}

/* ---- 2. 64-gon prism: exact prism formulas and the cylinder limit --------------------- */

/* an ASCII STL repeats every corner per triangle (36 vertices for a box): the weld joins the
 * bit-identical positions into the box's 8, numbered in the order they first appear, and the
 * solid is closed with the box's volume */
static int test_stl_corners_welded(void) {
    double v[24];
    int tri[36];
    make_box(BOX_A, BOX_B, BOX_C, 1.0, v, tri);
    const char *path = tmp_path("box.stl");
    FILE *fp = fopen(path, "w");
    ENSURE(fp != NULL);
    fprintf(fp, "solid box\n");
    for (int t = 0; t < 12; t++) {
        fprintf(fp, " facet normal 0 0 0\n  outer loop\n");
        for (int k = 0; k < 3; k++) {
            const double *p = &v[3 * tri[3 * t + k]];
            fprintf(fp, "   vertex %.9g %.9g %.9g\n", p[0], p[1], p[2]);
        }
        fprintf(fp, "  endloop\n endfacet\n");
    }
    fprintf(fp, "endsolid box\n");
    ENSURE(fclose(fp) == 0);
    MeshPlacement pl = mesh_placement_default(); /* identity: vertices as in the file */
    Mesh m;
    char err[512];
    ENSURE(mesh_load(path, &pl, &m, err, sizeof err) == 0);
    ENSURE(m.nvertices == 8 && m.ntriangles == 12);
    ENSURE(mesh_check_solid(&m, err, sizeof err) == 0);
    ENSURE_REL(mesh_signed_volume(&m), BOX_A * BOX_B * BOX_C, 1e-6);
    /* first-seen order: vertex 0 is the first triangle's first corner, and every index of the
     * first triangle is a new vertex in turn (0, 1, 2) */
    ENSURE(m.indices[0] == 0 && m.indices[1] == 1 && m.indices[2] == 2);
    for (int k = 0; k < 3; k++) ENSURE(fabs(m.vertices[k] - v[3 * tri[0] + k]) < 1e-6);
    mesh_free(&m);
    return 0;
}

static int test_prism_cylinder(void) {
    dInitODE2(0);
    const double r = 0.015, L = 0.26;
    double v[3 * PRISM_NV];
    int tri[3 * PRISM_NT];
    make_prism(r, L, v, tri);
    const char *path = tmp_path("prism.obj");
    ENSURE(write_obj(path, v, PRISM_NV, tri, PRISM_NT) == 0);
    Mesh m;
    char err[512];
    ENSURE(mesh_load(path, NULL, &m, err, sizeof err) == 0);
    ENSURE(mesh_check_solid(&m, err, sizeof err) == 0);
    MassProps p;
    ENSURE(massprops_from_mesh(&m, DENSITY, &p, err, sizeof err) == 0);
    /* exact regular n-gon prism: area A = n r^2 sin(a)/2, polar moment J = n r^4 sin(a)(2 + cos a)/12 */
    const double a = 2.0 * ELBOW_PI / PRISM_N;
    double A = 0.5 * PRISM_N * r * r * sin(a), J = PRISM_N * pow(r, 4) * sin(a) * (2.0 + cos(a)) / 12.0;
    double mass = DENSITY * A * L, Iax = DENSITY * L * J, Itr = mass * L * L / 12.0 + 0.5 * DENSITY * L * J;
    ENSURE_REL(p.mass, mass, 1e-6);
    ENSURE_REL(p.inertia[1], Iax, 1e-6);
    ENSURE_REL(p.inertia[0], Itr, 1e-6);
    ENSURE_REL(p.inertia[2], Itr, 1e-6);
    for (int k = 0; k < 3; k++) ENSURE_NEAR(p.com[k], 0.0, 1e-9);
    for (int k = 3; k < 6; k++) ENSURE_NEAR(p.inertia[k], 0.0, 1e-6 * Itr);
    /* true cylinder: mass and transverse within 0.2 %; the axial moment of the inscribed
     * 64-gon is low by a^2/3 = 0.32 %, so it gets 0.4 % */
    double mc = DENSITY * ELBOW_PI * r * r * L;
    ENSURE_REL(p.mass, mc, 2e-3);
    ENSURE_REL(p.inertia[0], mc * (3.0 * r * r + L * L) / 12.0, 2e-3);
    ENSURE_REL(p.inertia[1], 0.5 * mc * r * r, 4e-3);
    ENSURE(p.inertia[1] < 0.5 * mc * r * r); /* inscribed: strictly below */
    mesh_free(&m);
    dCloseODE();
    return 0;
}

/* ---- 3. invalid meshes and files ----------------------------------------------------- */

static int test_rejects_bad_meshes(void) {
    double v[3 * PRISM_NV];
    int tri[3 * PRISM_NT];
    make_prism(0.015, 0.26, v, tri);
    Mesh m;
    char err[512];

    /* open: top cap missing */
    const char *open_path = tmp_path("open.obj");
    ENSURE(write_obj(open_path, v, PRISM_NV, tri, PRISM_NT - PRISM_N) == 0);
    ENSURE(mesh_load(open_path, NULL, &m, err, sizeof err) == 0);
    ENSURE(mesh_check_solid(&m, err, sizeof err) != 0);
    ENSURE(strstr(err, "open") != NULL);
    mesh_free(&m);

    /* flipped winding */
    int flipped[3 * PRISM_NT];
    for (int t = 0; t < PRISM_NT; t++) {
        flipped[3 * t] = tri[3 * t];
        flipped[3 * t + 1] = tri[3 * t + 2];
        flipped[3 * t + 2] = tri[3 * t + 1];
    }
    const char *flip_path = tmp_path("flipped.obj");
    ENSURE(write_obj(flip_path, v, PRISM_NV, flipped, PRISM_NT) == 0);
    ENSURE(mesh_load(flip_path, NULL, &m, err, sizeof err) == 0);
    ENSURE(mesh_check_solid(&m, err, sizeof err) != 0);
    ENSURE(strstr(err, "inverted") != NULL);
    mesh_free(&m);
    /* ... and the same mesh unflipped passes (the checks above are not always-fail) */
    const char *good_path = tmp_path("good_prism.obj");
    ENSURE(write_obj(good_path, v, PRISM_NV, tri, PRISM_NT) == 0);
    ENSURE(mesh_load(good_path, NULL, &m, err, sizeof err) == 0);
    ENSURE(mesh_check_solid(&m, err, sizeof err) == 0);
    mesh_free(&m);

    /* one triangle of the side used twice in the same direction: inconsistent winding */
    int dup[3 * PRISM_NT];
    memcpy(dup, tri, sizeof dup);
    int s0 = 3 * PRISM_N; /* first side triangle, replace its partner quad half by a copy */
    dup[s0 + 3] = tri[s0 + 0]; dup[s0 + 4] = tri[s0 + 1]; dup[s0 + 5] = tri[s0 + 2];
    const char *dup_path = tmp_path("dup.obj");
    ENSURE(write_obj(dup_path, v, PRISM_NV, dup, PRISM_NT) == 0);
    ENSURE(mesh_load(dup_path, NULL, &m, err, sizeof err) == 0);
    ENSURE(mesh_check_solid(&m, err, sizeof err) != 0);
    mesh_free(&m);

    /* degenerate: a closed box plus a closed zero-area sliver (0, 1, mid(0,1)) both ways */
    double bv[27];
    int bt[42];
    make_box(BOX_A, BOX_B, BOX_C, 1.0, bv, bt);
    for (int k = 0; k < 3; k++) bv[24 + k] = 0.5 * (bv[k] + bv[3 + k]);
    int extra[6] = {0, 1, 8, 0, 8, 1};
    memcpy(&bt[36], extra, sizeof extra);
    Mesh d;
    memset(&d, 0, sizeof d);
    d.vertices = bv;
    d.indices = (uint32_t *)malloc(sizeof(uint32_t) * 42);
    ENSURE(d.indices != NULL);
    for (int k = 0; k < 42; k++) d.indices[k] = (uint32_t)bt[k];
    d.nvertices = 9;
    d.ntriangles = 14;
    for (int k = 0; k < 3; k++) {
        d.bbox_min[k] = -0.5 * (k == 0 ? BOX_A : k == 1 ? BOX_B : BOX_C);
        d.bbox_max[k] = -d.bbox_min[k];
    }
    int rc = mesh_check_solid(&d, err, sizeof err);
    d.ntriangles = 12; /* without the sliver: valid */
    int rc_box = mesh_check_solid(&d, err + 256, sizeof err - 256);
    d.ntriangles = 14;
    mesh_check_solid(&d, err, 256);
    free(d.indices);
    ENSURE(rc != 0);
    ENSURE(strstr(err, "degenerate") != NULL);
    ENSURE(rc_box == 0);

    /* zero-volume sheet: a triangle and its reverse (closed, consistently paired) */
    double sv[9] = {0, 0, 0, 0.1, 0, 0, 0, 0.1, 0};
    int st[6] = {0, 1, 2, 0, 2, 1};
    const char *sheet_path = tmp_path("sheet.obj");
    ENSURE(write_obj(sheet_path, sv, 3, st, 2) == 0);
    ENSURE(mesh_load(sheet_path, NULL, &m, err, sizeof err) == 0);
    ENSURE(mesh_check_solid(&m, err, sizeof err) != 0);
    ENSURE(strstr(err, "zero volume") != NULL);
    MassProps p;
    dInitODE2(0);
    ENSURE(massprops_from_mesh(&m, DENSITY, &p, err, sizeof err) != 0); /* not physical either */
    ENSURE(p.mass == 0.0);
    dCloseODE();
    mesh_free(&m);

    /* missing file */
    const char *missing = "/tmp/elbow_no_such_dir_zz/none.obj";
    ENSURE(mesh_load(missing, NULL, &m, err, sizeof err) != 0);
    ENSURE(strstr(err, missing) != NULL);
    ENSURE(m.vertices == NULL && m.ntriangles == 0);

    /* garbage bytes with .obj and with an unknown extension */
    unsigned char junk[4096];
    uint32_t s = 12345u;
    for (size_t i = 0; i < sizeof junk; i++) {
        s = s * 1664525u + 1013904223u;
        junk[i] = (unsigned char)(s >> 24);
    }
    const char *names[2] = {"garbage.obj", "garbage.xyz"};
    for (int g = 0; g < 2; g++) {
        const char *gp = tmp_path(names[g]);
        FILE *fp = fopen(gp, "wb");
        ENSURE(fp != NULL);
        ENSURE(fwrite(junk, 1, sizeof junk, fp) == sizeof junk);
        ENSURE(fclose(fp) == 0);
        ENSURE(mesh_load(gp, NULL, &m, err, sizeof err) != 0);
        ENSURE(strstr(err, gp) != NULL);
        ENSURE(m.vertices == NULL);
    }

    /* bad placement */
    MeshPlacement bad = mesh_placement_default();
    bad.scale = 0.0;
    ENSURE(mesh_load(good_path, &bad, &m, err, sizeof err) != 0);
    ENSURE(strstr(err, good_path) != NULL);
    return 0;
}

/* ---- 4. units: a millimetre file with scale 0.001 ------------------------------------ */

static int test_millimetre_scale(void) {
    dInitODE2(0);
    double v[24];
    int tri[36];
    char err[512];
    make_box(BOX_A, BOX_B, BOX_C, 1000.0, v, tri);
    const char *mm = tmp_path("box_mm.obj");
    ENSURE(write_obj(mm, v, 8, tri, 12) == 0);
    make_box(BOX_A, BOX_B, BOX_C, 1.0, v, tri);
    const char *m1 = tmp_path("box_m.obj");
    ENSURE(write_obj(m1, v, 8, tri, 12) == 0);
    MeshPlacement pl = test_placement();
    Mesh a, b;
    ENSURE(mesh_load(m1, &pl, &a, err, sizeof err) == 0);
    pl.scale = 0.001;
    ENSURE(mesh_load(mm, &pl, &b, err, sizeof err) == 0);
    MassProps pa, pb;
    ENSURE(massprops_from_mesh(&a, DENSITY, &pa, err, sizeof err) == 0);
    ENSURE(massprops_from_mesh(&b, DENSITY, &pb, err, sizeof err) == 0);
    ENSURE_REL(pb.mass, pa.mass, 1e-9);
    ENSURE_REL(pb.mass, DENSITY * BOX_A * BOX_B * BOX_C, ODE_MASS_REL);
    for (int k = 0; k < 3; k++) ENSURE_NEAR(pb.com[k], pa.com[k], 1e-9);
    for (int k = 0; k < 6; k++) ENSURE_NEAR(pb.inertia[k], pa.inertia[k], 1e-9 * max_moment(pa.inertia));
    for (int k = 0; k < 3; k++) ENSURE_NEAR(b.bbox_max[k], a.bbox_max[k], 1e-12);
    /* without the scale the same file is 1e9 times the volume */
    Mesh c;
    pl.scale = 1.0;
    ENSURE(mesh_load(mm, &pl, &c, err, sizeof err) == 0);
    ENSURE_REL(mesh_signed_volume(&c), 1e9 * BOX_A * BOX_B * BOX_C, 1e-9);
    mesh_free(&a);
    mesh_free(&b);
    mesh_free(&c);
    dCloseODE();
    return 0;
}

/* ---- 5. massprops_add and massprops_from_mesh_mass ----------------------------------- */

static int load_box_props(double a, double b, double c, const double offset_body[3], const char *name,
                          MassProps *p, Mesh *keep) {
    double v[24];
    int tri[36];
    char err[512];
    make_box(a, b, c, 1.0, v, tri);
    const char *path = tmp_path(name);
    if (write_obj(path, v, 8, tri, 12)) return 1;
    MeshPlacement pl = test_placement();
    double R[9], o[3];
    m3_from_xyz_body(R, DEG2RAD(pl.rotation_deg[0]), DEG2RAD(pl.rotation_deg[1]), DEG2RAD(pl.rotation_deg[2]));
    m3_mulv(o, R, offset_body);
    v3_add(pl.translation, pl.translation, o);
    Mesh m;
    if (mesh_load(path, &pl, &m, err, sizeof err)) return 1;
    int rc = massprops_from_mesh(&m, DENSITY, p, err, sizeof err);
    if (keep) *keep = m;
    else mesh_free(&m);
    return rc;
}

static int test_massprops_add_and_scale(void) {
    dInitODE2(0);
    const double left[3] = {-0.5 * BOX_A, 0, 0}, right[3] = {0.5 * BOX_A, 0, 0}, mid[3] = {0, 0, 0};
    MassProps p1, p2, pl;
    Mesh longbox;
    ENSURE(load_box_props(BOX_A, BOX_B, BOX_C, left, "half_l.obj", &p1, NULL) == 0);
    ENSURE(load_box_props(BOX_A, BOX_B, BOX_C, right, "half_r.obj", &p2, NULL) == 0);
    ENSURE(load_box_props(2.0 * BOX_A, BOX_B, BOX_C, mid, "long.obj", &pl, &longbox) == 0);
    MassProps sum = p1;
    massprops_add(&sum, &p2);
    ENSURE_REL(sum.mass, pl.mass, ODE_MASS_REL);
    for (int k = 0; k < 3; k++) ENSURE_NEAR(sum.com[k], pl.com[k], 1e-9);
    double tol = ODE_MASS_REL * max_moment(pl.inertia);
    for (int k = 0; k < 6; k++) ENSURE_NEAR(sum.inertia[k], pl.inertia[k], tol);
    /* pure arithmetic (no ODE): closed-form halves add up to the closed-form long box */
    {
        double R[9], o[3], c0[3] = {0.1, 0.05, 0.02};
        m3_from_xyz_body(R, DEG2RAD(10.0), DEG2RAD(20.0), DEG2RAD(30.0));
        double mh = DENSITY * BOX_A * BOX_B * BOX_C, ml = 2.0 * mh, L = 2.0 * BOX_A;
        double dh[3] = {mh * (BOX_B * BOX_B + BOX_C * BOX_C) / 12.0, mh * (BOX_A * BOX_A + BOX_C * BOX_C) / 12.0,
                        mh * (BOX_A * BOX_A + BOX_B * BOX_B) / 12.0};
        double dl[3] = {ml * (BOX_B * BOX_B + BOX_C * BOX_C) / 12.0, ml * (L * L + BOX_C * BOX_C) / 12.0,
                        ml * (L * L + BOX_B * BOX_B) / 12.0};
        MassProps a1, a2, al;
        a1.mass = a2.mass = mh;
        al.mass = ml;
        rotate_diag(R, dh, a1.inertia);
        rotate_diag(R, dh, a2.inertia);
        rotate_diag(R, dl, al.inertia);
        m3_mulv(o, R, left);
        v3_add(a1.com, c0, o);
        m3_mulv(o, R, right);
        v3_add(a2.com, c0, o);
        v3_copy(al.com, c0);
        massprops_add(&a1, &a2);
        ENSURE_REL(a1.mass, al.mass, 1e-12);
        for (int k = 0; k < 3; k++) ENSURE_NEAR(a1.com[k], al.com[k], 1e-12);
        for (int k = 0; k < 6; k++) ENSURE_NEAR(a1.inertia[k], al.inertia[k], 1e-12 * max_moment(al.inertia));
    }
    /* the halves alone are clearly different from the whole (the test can fail) */
    ENSURE(fabs(p1.inertia[1] * 2.0 - pl.inertia[1]) > 1e3 * tol);

    /* from_mesh_mass: exact total, inertia linear in mass */
    char err[512];
    MassProps q1, q2;
    ENSURE(massprops_from_mesh_mass(&longbox, 2.0, &q1, err, sizeof err) == 0);
    ENSURE(massprops_from_mesh_mass(&longbox, 6.0, &q2, err, sizeof err) == 0);
    ENSURE(q1.mass == 2.0 && q2.mass == 6.0);
    double ratio = 2.0 / pl.mass;
    for (int k = 0; k < 6; k++) {
        ENSURE_NEAR(q1.inertia[k], ratio * pl.inertia[k], 1e-9 * ratio * max_moment(pl.inertia));
        ENSURE_NEAR(q2.inertia[k], 3.0 * q1.inertia[k], 1e-9 * 3.0 * max_moment(q1.inertia));
    }
    for (int k = 0; k < 3; k++) ENSURE_NEAR(q1.com[k], pl.com[k], 1e-9);
    ENSURE(massprops_from_mesh_mass(&longbox, -1.0, &q1, err, sizeof err) != 0);
    ENSURE(massprops_from_mesh(&longbox, 0.0, &q1, err, sizeof err) != 0);
    mesh_free(&longbox);
    dCloseODE();
    return 0;
}

/* ---- 6. the shipped bone meshes ------------------------------------------------------ */

/* generalized winding number of p w.r.t. a closed mesh (~1 inside, ~0 outside) */
static double winding_number(const Mesh *m, const double p[3]) {
    double sum = 0.0;
    for (int t = 0; t < m->ntriangles; t++) {
        double a[3], b[3], c[3], bc[3];
        v3_sub(a, &m->vertices[3 * (size_t)m->indices[3 * t]], p);
        v3_sub(b, &m->vertices[3 * (size_t)m->indices[3 * t + 1]], p);
        v3_sub(c, &m->vertices[3 * (size_t)m->indices[3 * t + 2]], p);
        double la = v3_norm(a), lb = v3_norm(b), lc = v3_norm(c);
        v3_cross(bc, b, c);
        double num = v3_dot(a, bc);
        double den = la * lb * lc + v3_dot(a, b) * lc + v3_dot(b, c) * la + v3_dot(c, a) * lb;
        sum += 2.0 * atan2(num, den);
    }
    return sum / (4.0 * ELBOW_PI);
}

static double nearest_vertex(const Mesh *m, const double p[3]) {
    double best = HUGE_VAL;
    for (int i = 0; i < m->nvertices; i++) best = fmin(best, v3_dist(&m->vertices[3 * (size_t)i], p));
    return best;
}

enum { HUMERUS, ULNA, RADIUS, HAND, NBONE };
static const char *BONE_FILES[NBONE] = {"meshes/humerus.obj", "meshes/ulna.obj", "meshes/radius.obj",
                                        "meshes/hand.obj"};
static const double BONE_LENGTH[NBONE] = {0.30, 0.26, 0.24, 0.19};

static int test_shipped_meshes(void) {
    dInitODE2(0);
    Mesh b[NBONE];
    char err[512];
    for (int i = 0; i < NBONE; i++) {
        if (mesh_load(BONE_FILES[i], NULL, &b[i], err, sizeof err)) {
            fprintf(stderr, "%s\n", err);
            ENSURE(0);
        }
        if (mesh_check_solid(&b[i], err, sizeof err)) {
            fprintf(stderr, "%s: %s\n", BONE_FILES[i], err);
            ENSURE(0);
        }
        ENSURE(b[i].ntriangles >= 2000 && b[i].ntriangles <= 10000);
        ENSURE_NEAR(b[i].bbox_max[1] - b[i].bbox_min[1], BONE_LENGTH[i], 0.015);
        MassProps p;
        ENSURE(massprops_from_mesh(&b[i], 1500.0, &p, err, sizeof err) == 0);
        ENSURE(p.mass > 0.02 && p.mass < 0.8); /* bone-sized */
        ENSURE(p.com[1] > b[i].bbox_min[1] && p.com[1] < b[i].bbox_max[1]);
    }
    /* stacked top to bottom: humerus above the forearm bones, the hand below them */
    ENSURE(b[HUMERUS].bbox_max[1] > 0.28 && b[HUMERUS].bbox_min[1] > -0.015);
    ENSURE(b[HAND].bbox_max[1] < b[RADIUS].bbox_min[1] + 0.002);
    ENSURE(b[HAND].bbox_max[1] < b[ULNA].bbox_min[1]);
    ENSURE_NEAR(b[HAND].bbox_min[1], -0.44, 0.01);
    ENSURE_NEAR(b[HAND].bbox_max[2] - b[HAND].bbox_min[2], 0.08, 0.02);

    /* joint landmarks */
    const double T[3] = {0, 0, -0.010}, C[3] = {0, 0, 0.012}, U[3] = {0, -0.228, -0.004};
    const double H[3] = {-0.005, 0.280, -0.008}, RH[3] = {0, -0.018, 0.012}, DR[3] = {0, -0.236, 0.020};
    const double ME[3] = {0, 0.005, -0.035}, LE[3] = {0, 0.005, 0.030};
    ENSURE(nearest_vertex(&b[HUMERUS], T) < 0.013);
    ENSURE(nearest_vertex(&b[HUMERUS], C) < 0.013);
    ENSURE(nearest_vertex(&b[ULNA], U) < 0.012);
    ENSURE(nearest_vertex(&b[RADIUS], C) < 0.015);
    ENSURE(nearest_vertex(&b[HUMERUS], ME) < 0.004);
    ENSURE(nearest_vertex(&b[HUMERUS], LE) < 0.004);
    ENSURE_NEAR(winding_number(&b[HUMERUS], T), 1.0, 1e-6);
    ENSURE_NEAR(winding_number(&b[HUMERUS], C), 1.0, 1e-6);
    ENSURE_NEAR(winding_number(&b[HUMERUS], H), 1.0, 1e-6);
    ENSURE_NEAR(winding_number(&b[ULNA], U), 1.0, 1e-6);
    ENSURE_NEAR(winding_number(&b[RADIUS], RH), 1.0, 1e-6);
    ENSURE_NEAR(winding_number(&b[RADIUS], DR), 1.0, 1e-6);
    /* the joint centres are in the right bone only */
    ENSURE_NEAR(winding_number(&b[ULNA], T), 0.0, 1e-6);
    ENSURE_NEAR(winding_number(&b[RADIUS], C), 0.0, 1e-6);
    ENSURE_NEAR(winding_number(&b[RADIUS], U), 0.0, 1e-6);
    ENSURE_NEAR(winding_number(&b[ULNA], RH), 0.0, 1e-6);

    /* no bone's vertex lies inside another bone (no interpenetration in the reference pose) */
    for (int i = 0; i < NBONE; i++)
        for (int j = 0; j < NBONE; j++) {
            if (i == j) continue;
            int inside = 0;
            for (int v = 0; v < b[i].nvertices; v++) {
                const double *q = &b[i].vertices[3 * (size_t)v];
                int near = 1;
                for (int k = 0; k < 3; k++)
                    near &= q[k] > b[j].bbox_min[k] - 1e-9 && q[k] < b[j].bbox_max[k] + 1e-9;
                if (near && winding_number(&b[j], q) > 0.5) inside++;
            }
            if (inside) fprintf(stderr, "%d vertices of %s inside %s\n", inside, BONE_FILES[i], BONE_FILES[j]);
            ENSURE(inside == 0);
        }
    for (int i = 0; i < NBONE; i++) mesh_free(&b[i]);
    dCloseODE();
    return 0;
}

/* ---- hostile files: header counts, special files ------------------------------------- */

static int write_bytes(const char *path, const void *data, size_t n) {
    FILE *f = fopen(path, "wb");
    if (!f) return 1;
    size_t w = fwrite(data, 1, n, f);
    return fclose(f) != 0 || w != n;
}

static long peak_rss_kb(void) {
    struct rusage ru;
    getrusage(RUSAGE_SELF, &ru);
    return ru.ru_maxrss;
}

/* a few hundred bytes whose header promises tens of millions of elements: refused by the
 * size check with a message, and the process's peak memory stays where it was (before the
 * check assimp reserved 12 bytes per promised PLY vertex: 600 MB for 50,000,000) */
static int test_header_counts_checked_against_size(void) {
    Mesh m;
    char err[512];
    long rss0 = peak_rss_kb();

    /* binary PLY: 50,000,000 vertices (12 bytes each) promised, 3 given */
    char ply[512];
    int n = snprintf(ply, sizeof ply,
                     "ply\nformat binary_little_endian 1.0\nelement vertex 50000000\nproperty float x\n"
                     "property float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                     "end_header\n");
    memset(ply + n, 0, 36 + 13);
    const char *ply_path = tmp_path("huge_count.ply");
    ENSURE(write_bytes(ply_path, ply, (size_t)n + 36 + 13) == 0);
    ENSURE(mesh_load(ply_path, NULL, &m, err, sizeof err) != 0);
    ENSURE(strstr(err, "PLY header promises more data than the file holds") != NULL);
    ENSURE(m.vertices == NULL && m.nvertices == 0);

    /* ASCII PLY: the same with text data */
    const char ply_ascii[] = "ply\nformat ascii 1.0\nelement vertex 40000000\nproperty float x\nproperty float y\n"
                             "property float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n"
                             "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    const char *plya_path = tmp_path("huge_count_ascii.ply");
    ENSURE(write_bytes(plya_path, ply_ascii, sizeof ply_ascii - 1) == 0);
    ENSURE(mesh_load(plya_path, NULL, &m, err, sizeof err) != 0);
    ENSURE(strstr(err, "PLY header promises more data") != NULL);

    /* binary STL: 4,000,000,000 triangles promised in 134 bytes */
    unsigned char stl[84 + 50];
    memset(stl, 0, sizeof stl);
    uint32_t count = 4000000000u;
    stl[80] = (unsigned char)(count & 0xff);
    stl[81] = (unsigned char)(count >> 8 & 0xff);
    stl[82] = (unsigned char)(count >> 16 & 0xff);
    stl[83] = (unsigned char)(count >> 24 & 0xff);
    const char *stl_path = tmp_path("huge_count.stl");
    ENSURE(write_bytes(stl_path, stl, sizeof stl) == 0);
    ENSURE(mesh_load(stl_path, NULL, &m, err, sizeof err) != 0);
    ENSURE(strstr(err, "binary STL header says 4000000000 triangles") != NULL);

    /* OFF: 30,000,000 vertices and faces promised */
    const char off[] = "OFF\n# comment\n30000000 30000000 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n";
    const char *off_path = tmp_path("huge_count.off");
    ENSURE(write_bytes(off_path, off, sizeof off - 1) == 0);
    ENSURE(mesh_load(off_path, NULL, &m, err, sizeof err) != 0);
    ENSURE(strstr(err, "OFF header promises 30000000 vertices") != NULL);
    /* a count with a suffix: assimp reads its leading digits (a million here) */
    const char off_suffix[] = "OFF\n1000000000 1000000% 0\n0 0 0\n";
    ENSURE(write_bytes(off_path, off_suffix, sizeof off_suffix - 1) == 0);
    ENSURE(mesh_load(off_path, NULL, &m, err, sizeof err) != 0);
    ENSURE(strstr(err, "the face count '1000000%' is not a whole number") != NULL);

    /* binary PLY with right header counts but one face whose list count (in the body) is
     * 2,000,000,000: assimp reserved 8 GB for it (found by fuzz_mesh_header) */
    char plyl[512];
    n = snprintf(plyl, sizeof plyl,
                 "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                 "property float z\nelement face 1\nproperty list uint int vertex_indices\nend_header\n");
    memset(plyl + n, 0, 36);
    uint32_t lc = 2000000000u;
    memcpy(plyl + n + 36, &lc, 4); /* little-endian host assumed, as the header says */
    memset(plyl + n + 40, 0, 12);
    const char *plyl_path = tmp_path("huge_list.ply");
    ENSURE(write_bytes(plyl_path, plyl, (size_t)n + 52) == 0);
    ENSURE(mesh_load(plyl_path, NULL, &m, err, sizeof err) != 0);
    ENSURE(strstr(err, "a list of 2000000000 entries runs past the end of the file") != NULL);

    /* faces with empty index lists, then another element: assimp grew past 17 GB on it (found
     * by fuzz_mesh_header, regressions/header-assimp-ply-edge-element-oom); binary and ASCII */
    char ply0[512];
    n = snprintf(ply0, sizeof ply0,
                 "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                 "property float z\nelement face 3\nproperty list int int vertex_indices\nelement edge 1\n"
                 "property int vertex1\nproperty int vertex2\nend_header\n");
    memset(ply0 + n, 0, 36 + 12 + 8);
    uint32_t big = 54493350u;
    memcpy(ply0 + n + 48, &big, 4);
    const char *ply0_path = tmp_path("empty_faces.ply");
    ENSURE(write_bytes(ply0_path, ply0, (size_t)n + 56) == 0);
    ENSURE(mesh_load(ply0_path, NULL, &m, err, sizeof err) != 0);
    ENSURE(strstr(err, "PLY face 0 has 0 vertex indices (a face needs at least 3)") != NULL);
    const char ply2a[] = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                         "property float z\nelement face 2\nproperty list uchar int vertex_indices\nend_header\n"
                         "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n2 0 1\n";
    ENSURE(write_bytes(ply0_path, ply2a, sizeof ply2a - 1) == 0);
    ENSURE(mesh_load(ply0_path, NULL, &m, err, sizeof err) != 0);
    ENSURE(strstr(err, "PLY face 1 has 2 vertex indices (a face needs at least 3)") != NULL);

    /* an element declared twice: assimp sized its vertex (face) array by the first one and
     * wrote the second one's entries past its end, a heap overflow seen only by valgrind
     * (found by fuzz_mesh_header, regressions/header-assimp-ply-duplicate-element-overflow);
     * ASCII vertex twice, binary face twice */
    const char plydv[] = "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                         "property float z\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                         "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                         "0 0 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 1 2\n";
    const char *plyd_path = tmp_path("duplicate_element.ply");
    ENSURE(write_bytes(plyd_path, plydv, sizeof plydv - 1) == 0);
    ENSURE(mesh_load(plyd_path, NULL, &m, err, sizeof err) != 0);
    ENSURE(strstr(err, "PLY header declares element 'vertex' twice (each element once)") != NULL);
    char plydf[512];
    n = snprintf(plydf, sizeof plydf,
                 "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                 "property float z\nelement face 1\nproperty list uchar int vertex_indices\nelement face 3\n"
                 "property list uchar int vertex_indices\nend_header\n");
    static const float tetra[12] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1};
    static const int32_t tris[4][3] = {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}, {1, 3, 2}};
    memcpy(plydf + n, tetra, sizeof tetra); /* little-endian host assumed, as the header says */
    size_t at = (size_t)n + sizeof tetra;
    for (int f = 0; f < 4; f++) {
        plydf[at++] = 3;
        memcpy(plydf + at, tris[f], sizeof tris[f]);
        at += sizeof tris[f];
    }
    ENSURE(write_bytes(plyd_path, plydf, at) == 0);
    ENSURE(mesh_load(plyd_path, NULL, &m, err, sizeof err) != 0);
    ENSURE(strstr(err, "PLY header declares element 'face' twice (each element once)") != NULL);
    /* 'tristrips' fills the same face array: one strip, then three faces overflowed it too */
    const char plyts[] = "ply\nformat ascii 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                         "property float z\nelement tristrips 1\nproperty list int int vertex_indices\n"
                         "element face 3\nproperty list uchar int vertex_indices\nend_header\n"
                         "0 0 0\n1 0 0\n0 1 0\n0 0 1\n6 0 1 2 3 0 1\n3 0 2 3\n3 0 3 1\n3 1 3 2\n";
    ENSURE(write_bytes(plyd_path, plyts, sizeof plyts - 1) == 0);
    ENSURE(mesh_load(plyd_path, NULL, &m, err, sizeof err) != 0);
    ENSURE(strstr(err, "PLY header declares both a 'face' and a 'tristrips' element (one of them only)") != NULL);
    /* the same faces as one element load */
    n = snprintf(plydf, sizeof plydf,
                 "ply\nformat binary_little_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                 "property float z\nelement face 4\nproperty list uchar int vertex_indices\nend_header\n");
    memcpy(plydf + n, tetra, sizeof tetra);
    at = (size_t)n + sizeof tetra;
    for (int f = 0; f < 4; f++) {
        plydf[at++] = 3;
        memcpy(plydf + at, tris[f], sizeof tris[f]);
        at += sizeof tris[f];
    }
    ENSURE(write_bytes(plyd_path, plydf, at) == 0);
    ENSURE(mesh_load(plyd_path, NULL, &m, err, sizeof err) == 0);
    ENSURE(m.ntriangles == 4);
    mesh_free(&m);

    long grown = peak_rss_kb() - rss0;
    printf("  peak RSS grew by %ld kB over four files promising 10^7..10^9 elements\n", grown);
    ENSURE(grown < 64 * 1024);

    /* a correct small file of each kind still loads */
    const char ok_off[] = "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n3 0 2 1\n3 0 1 3\n3 0 3 2\n3 1 2 3\n";
    const char *okoff_path = tmp_path("tetra.off");
    ENSURE(write_bytes(okoff_path, ok_off, sizeof ok_off - 1) == 0);
    ENSURE(mesh_load(okoff_path, NULL, &m, err, sizeof err) == 0);
    ENSURE(m.ntriangles == 4);
    mesh_free(&m);
    return 0;
}

static void alarm_fail(int sig) {
    (void)sig;
    static const char msg[] = "test_mesh: mesh_load blocked on a FIFO (alarm after 10 s)\n";
    (void)!write(2, msg, sizeof msg - 1);
    _exit(1);
}

/* only regular files are read: a FIFO (no writer: an open without O_NONBLOCK would wait
 * forever) and a directory are refused with a message; an OBJ's mtllib naming a FIFO is
 * never opened (materials are not read) */
static int test_special_files_refused(void) {
    Mesh m;
    char err[512];
    signal(SIGALRM, alarm_fail);
    alarm(10);
    const char *fifo = tmp_path("fifo.obj");
    ENSURE(mkfifo(fifo, 0600) == 0);
    ENSURE(mesh_load(fifo, NULL, &m, err, sizeof err) != 0);
    ENSURE(strstr(err, "FIFO") != NULL && strstr(err, "regular files") != NULL);
    ENSURE(mesh_load(g_dir, NULL, &m, err, sizeof err) != 0);
    ENSURE(strstr(err, "directory") != NULL);
    ENSURE(mesh_load("/dev/zero", NULL, &m, err, sizeof err) != 0);
    ENSURE(strstr(err, "device") != NULL);

    const char *mtl_fifo = tmp_path("materials.mtl");
    ENSURE(mkfifo(mtl_fifo, 0600) == 0);
    const char obj[] = "mtllib materials.mtl\nusemtl bone\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\n"
                       "f 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
    const char *obj_path = tmp_path("with_mtllib.obj");
    ENSURE(write_bytes(obj_path, obj, sizeof obj - 1) == 0);
    ENSURE(mesh_load(obj_path, NULL, &m, err, sizeof err) == 0);
    ENSURE(m.ntriangles == 4);
    ENSURE(mesh_check_solid(&m, err, sizeof err) == 0);
    mesh_free(&m);
    alarm(0);
    return 0;
}

/* distance [m] from p to triangle (a, b, c): the closest point by Voronoi regions (vertex,
 * edge or face), as in Ericson, Real-Time Collision Detection, 5.1.5 */
static double point_triangle_distance(const double p[3], const double a[3], const double b[3], const double c[3]) {
    double ab[3], ac[3], ap[3], bp[3], cp[3], q[3];
    v3_sub(ab, b, a);
    v3_sub(ac, c, a);
    v3_sub(ap, p, a);
    double d1 = v3_dot(ab, ap), d2 = v3_dot(ac, ap);
    if (d1 <= 0 && d2 <= 0) return v3_dist(p, a);
    v3_sub(bp, p, b);
    double d3 = v3_dot(ab, bp), d4 = v3_dot(ac, bp);
    if (d3 >= 0 && d4 <= d3) return v3_dist(p, b);
    double vc = d1 * d4 - d3 * d2;
    if (vc <= 0 && d1 >= 0 && d3 <= 0) {
        v3_madd(q, a, ab, d1 / (d1 - d3));
        return v3_dist(p, q);
    }
    v3_sub(cp, p, c);
    double d5 = v3_dot(ab, cp), d6 = v3_dot(ac, cp);
    if (d6 >= 0 && d5 <= d6) return v3_dist(p, c);
    double vb = d5 * d2 - d1 * d6;
    if (vb <= 0 && d2 >= 0 && d6 <= 0) {
        v3_madd(q, a, ac, d2 / (d2 - d6));
        return v3_dist(p, q);
    }
    double va = d3 * d6 - d5 * d4;
    if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0) {
        double bc[3];
        v3_sub(bc, c, b);
        v3_madd(q, b, bc, (d4 - d3) / ((d4 - d3) + (d5 - d6)));
        return v3_dist(p, q);
    }
    double den = 1.0 / (va + vb + vc);
    v3_madd(q, a, ab, vb * den);
    v3_madd(q, q, ac, vc * den);
    return v3_dist(p, q);
}

/* distance [m] from p to the surface of mesh m (every triangle) */
static double point_mesh_distance(const Mesh *m, const double p[3]) {
    double best = HUGE_VAL;
    for (int t = 0; t < m->ntriangles; t++) {
        const uint32_t *ix = m->indices + 3 * (size_t)t;
        best = fmin(best, point_triangle_distance(p, m->vertices + 3 * (size_t)ix[0], m->vertices + 3 * (size_t)ix[1],
                                                  m->vertices + 3 * (size_t)ix[2]));
    }
    return best;
}

/* every muscle attachment and via point of the shipped model (scenes/elbow.yaml) lies within
 * 5 mm of its bone's surface (the shipped meshes, reference frame), except the two triceps
 * via points that carry its line of action over the back of the distal humerus (15 and 20 mm
 * behind it, before its wrap cylinder): listed here, so that any other point drifting off
 * fails. The largest distance of each muscle is printed. */
static int test_attachments_on_bones(void) {
    static ElbowModel m;
    ElbowError err = {0};
    if (run_load_model("scenes/elbow.yaml", NULL, 0, &m, &err)) fprintf(stderr, "  %s\n", err.msg);
    ENSURE(err.code == 0 && m.nmuscles > 0);
    /* the distance is right on known cases: a vertex, and a point 3 mm off a face */
    const double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0, 1, 0}, off[3] = {0.2, 0.2, 0.003}, far[3] = {2, 0, 0};
    ENSURE_NEAR(point_triangle_distance(off, a, b, c), 0.003, 1e-12);
    ENSURE_NEAR(point_triangle_distance(far, a, b, c), 1.0, 1e-12);
    double worst = 0.0;
    int exempt = 0;
    for (int i = 0; i < m.nmuscles; i++) {
        double mx = 0.0;
        for (int k = 0; k < m.muscles[i].npoints; k++) {
            const PathPointDef *pp = &m.muscles[i].points[k];
            ENSURE(m.meshes[pp->body].ntriangles > 0);
            double dk = point_mesh_distance(&m.meshes[pp->body], pp->point);
            if (!strcmp(m.muscles[i].name, "triceps") && (k == 1 || k == 2) && k < m.muscles[i].npoints - 1) {
                printf("  triceps via point %d: %.2f mm behind the humerus (exempt)\n", k, 1000.0 * dk);
                exempt++;
                continue;
            }
            if (dk > 0.005) printf("  %s point %d (%s [%.4f, %.4f, %.4f]): %.2f mm\n", m.muscles[i].name, k, m.bodies[pp->body].name, pp->point[0], pp->point[1], pp->point[2], 1000.0 * dk);
            mx = fmax(mx, dk);
        }
        printf("  %-20s max %.2f mm from its bone's surface\n", m.muscles[i].name, 1000.0 * mx);
        worst = fmax(worst, mx);
    }
    model_free(&m);
    ENSURE(exempt == 2);
    ENSURE(worst <= 0.005);
    return 0;
}

/* the shipped hand meets the distal radius across a joint space: the carpus's vertices come
 * within 0.5-2.5 mm of the radius's surface (tools/meshgen.c cuts it JOINT_GAP = 1.2 mm from
 * the radius's field), and neither mesh has a vertex inside the other (winding number ~0).
 * Until issue 13's follow-up the carpus ended 6.5 mm short of the radius: the hand floated
 * below the forearm in every frame. */
static int test_hand_meets_radius(void) {
    dInitODE2(0);
    Mesh radius, hand;
    char err[512];
    ENSURE(mesh_load("meshes/radius.obj", NULL, &radius, err, sizeof err) == 0);
    ENSURE(mesh_load("meshes/hand.obj", NULL, &hand, err, sizeof err) == 0);
    double gap = HUGE_VAL, inside = 0;
    for (int i = 0; i < hand.nvertices; i++) {
        const double *p = &hand.vertices[3 * (size_t)i];
        if (p[1] < -0.262) continue; /* the carpus's top, under the radius */
        gap = fmin(gap, point_mesh_distance(&radius, p));
        inside = fmax(inside, fabs(winding_number(&radius, p)));
    }
    for (int i = 0; i < radius.nvertices; i++) {
        const double *p = &radius.vertices[3 * (size_t)i];
        if (p[1] > -0.235) continue; /* the distal radius */
        inside = fmax(inside, fabs(winding_number(&hand, p)));
    }
    printf("  hand to radius: %.2f mm; largest |winding number| of one mesh's vertex in the other %.2g\n", 1000 * gap,
           inside);
    mesh_free(&radius);
    mesh_free(&hand);
    dCloseODE();
    ENSURE(gap >= 0.0005 && gap <= 0.0025);
    ENSURE(inside < 0.01);
    return 0;
}

TEST_MAIN(test_box_closed_form, test_stl_corners_welded, test_prism_cylinder, test_rejects_bad_meshes, test_millimetre_scale,
          test_massprops_add_and_scale, test_shipped_meshes, test_header_counts_checked_against_size,
          test_special_files_refused, test_attachments_on_bones, test_hand_meets_radius)
