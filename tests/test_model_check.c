/* test_model_check: imperfect bone meshes (issue 14), convex-hull mass properties against
 * closed forms, the model report, the misplacement warnings (each fires on a crafted case and
 * is quiet on the shipped model), muscle-tendon lengths against an independent computation,
 * and tendon_slack_length: auto.
 *
 * Every mesh is made here by a fixture generator (no committed binaries): boxes and tubes
 * (capped n-gon prisms, optionally bent and scaled), with holes cut, a fin added (non-manifold
 * edges), the shell duplicated, written in millimetres, or rotated and offset in the file. They
 * go to a mkdtemp directory under /tmp, removed at exit. Runs from the repository root. */
#define _POSIX_C_SOURCE 200809L

#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <ode/ode.h>

#include "hull.h"
#include "kinematics.h"
#include "law_degroote.h"
#include "law_hill_flv.h"
#include "massprops.h"
#include "mesh.h"
#include "model_check.h"
#include "model_report.h"
#include "run.h"
#include "scene.h"
#include "test.h"
#include "vec3.h"

/* ---- temp files ---------------------------------------------------------------------- */

static char g_dir[64];
static char g_files[128][160];
static int g_nfiles;

static void cleanup_tmp(void) {
    for (int i = 0; i < g_nfiles; i++) unlink(g_files[i]);
    if (g_dir[0]) rmdir(g_dir);
}

static const char *tmp_path(const char *name) {
    if (!g_dir[0]) {
        strcpy(g_dir, "/tmp/elbow_test_check_XXXXXX");
        if (!mkdtemp(g_dir)) exit(2);
        atexit(cleanup_tmp);
    }
    if (g_nfiles >= 128) exit(2);
    snprintf(g_files[g_nfiles], sizeof g_files[0], "%s/%s", g_dir, name);
    return g_files[g_nfiles++];
}

/* ---- the fixture generator --------------------------------------------------------- */

#define FIX_MAXV 4096
#define FIX_MAXT 8192
typedef struct {
    double v[3 * FIX_MAXV];
    int t[3 * FIX_MAXT];
    int nv, nt;
} Fixture;

static int fix_vertex(Fixture *f, double x, double y, double z) {
    f->v[3 * f->nv] = x, f->v[3 * f->nv + 1] = y, f->v[3 * f->nv + 2] = z;
    return f->nv++;
}
static void fix_tri(Fixture *f, int a, int b, int c) {
    f->t[3 * f->nt] = a, f->t[3 * f->nt + 1] = b, f->t[3 * f->nt + 2] = c;
    f->nt++;
}

/* box [lo, hi] (CCW from outside): 8 vertices, 12 triangles */
static void fix_box(Fixture *f, const double lo[3], const double hi[3]) {
    f->nv = f->nt = 0;
    for (int i = 0; i < 8; i++) fix_vertex(f, (i & 1) ? hi[0] : lo[0], (i & 2) ? hi[1] : lo[1], (i & 4) ? hi[2] : lo[2]);
    static const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    for (int q = 0; q < 6; q++) {
        fix_tri(f, quads[q][0], quads[q][1], quads[q][2]);
        fix_tri(f, quads[q][0], quads[q][2], quads[q][3]);
    }
}

/* a tube of n sides, circumradius r, from y = 0 down to y = -L in `rings` rings, capped;
 * bend [rad]: the axis curves in the x-y plane through this total angle (0 = straight) */
static void fix_tube(Fixture *f, int n, double r, double L, int rings, double bend) {
    f->nv = f->nt = 0;
    for (int k = 0; k <= rings; k++) {
        double s = (double)k / rings, cx = 0, cy = -s * L, ang = 0;
        if (bend != 0) { /* arc of length L and total angle bend */
            double R = L / bend;
            ang = s * bend;
            cx = R * (1 - cos(ang));
            cy = -R * sin(ang);
        }
        for (int j = 0; j < n; j++) {
            double a = 2 * ELBOW_PI * j / n;
            /* ring in the plane normal to the axis: x' along the bend's normal, z */
            fix_vertex(f, cx + r * cos(a) * cos(ang), cy + r * cos(a) * sin(ang), -r * sin(a)); /* CCW outside */
        }
    }
    int top = fix_vertex(f, 0, 0, 0);
    double R = bend != 0 ? L / bend : 0;
    int bot = bend != 0 ? fix_vertex(f, R * (1 - cos(bend)), -R * sin(bend), 0) : fix_vertex(f, 0, -L, 0);
    for (int k = 0; k < rings; k++)
        for (int j = 0; j < n; j++) {
            int a = k * n + j, b = k * n + (j + 1) % n, c = (k + 1) * n + j, d = (k + 1) * n + (j + 1) % n;
            fix_tri(f, a, c, d);
            fix_tri(f, a, d, b);
        }
    for (int j = 0; j < n; j++) {
        fix_tri(f, top, j, (j + 1) % n);
        fix_tri(f, bot, rings * n + (j + 1) % n, rings * n + j);
    }
}

/* cut `count` triangles starting at `first` (a hole) */
static void fix_cut(Fixture *f, int first, int count) {
    memmove(&f->t[3 * first], &f->t[3 * (first + count)], sizeof(int) * 3 * (size_t)(f->nt - first - count));
    f->nt -= count;
}
/* a fin: one triangle on the edge of triangle 0 (that edge becomes non-manifold) */
static void fix_fin(Fixture *f) {
    int a = f->t[0], b = f->t[1];
    double *pa = &f->v[3 * a], *pb = &f->v[3 * b];
    int c = fix_vertex(f, 0.5 * (pa[0] + pb[0]) + 0.01, 0.5 * (pa[1] + pb[1]), 0.5 * (pa[2] + pb[2]) + 0.01);
    fix_tri(f, a, b, c);
}
/* every triangle once more: a duplicated shell */
static void fix_double(Fixture *f) {
    int nt = f->nt;
    for (int k = 0; k < nt; k++) fix_tri(f, f->t[3 * k], f->t[3 * k + 1], f->t[3 * k + 2]);
}
/* x' = R (s x) + t (R = body-fixed XYZ degrees, as MeshPlacement) */
static void fix_transform(Fixture *f, double s, const double rot_deg[3], const double t[3]) {
    double R[9];
    m3_from_xyz_body(R, DEG2RAD(rot_deg[0]), DEG2RAD(rot_deg[1]), DEG2RAD(rot_deg[2]));
    for (int i = 0; i < f->nv; i++) {
        double p[3] = {s * f->v[3 * i], s * f->v[3 * i + 1], s * f->v[3 * i + 2]}, q[3];
        m3_mulv(q, R, p);
        for (int k = 0; k < 3; k++) f->v[3 * i + k] = q[k] + t[k];
    }
}
static const char *fix_write(const Fixture *f, const char *name) {
    const char *path = tmp_path(name);
    FILE *fp = fopen(path, "w");
    if (!fp) exit(2);
    for (int i = 0; i < f->nv; i++) fprintf(fp, "v %.17g %.17g %.17g\n", f->v[3 * i], f->v[3 * i + 1], f->v[3 * i + 2]);
    for (int k = 0; k < f->nt; k++) fprintf(fp, "f %d %d %d\n", f->t[3 * k] + 1, f->t[3 * k + 1] + 1, f->t[3 * k + 2] + 1);
    if (fclose(fp)) exit(2);
    return path;
}
static const char *write_text(const char *name, const char *text) {
    const char *path = tmp_path(name);
    FILE *fp = fopen(path, "w");
    if (!fp || fputs(text, fp) < 0 || fclose(fp)) exit(2);
    return path;
}

static Fixture g_fix; /* large: static */

static int load_defects(const char *path, const MeshPlacement *pl, MeshDefects *d, Mesh *out) {
    char err[512];
    Mesh m;
    if (mesh_load(path, pl, &m, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 1;
    }
    int rc = mesh_defects(&m, d, err, sizeof err);
    if (out) *out = m;
    else mesh_free(&m);
    return rc;
}

/* ---- 1. defect counts of generated imperfect meshes ---------------------------------- */

static int test_defect_counts(void) {
    MeshDefects d;
    const int n = 12, rings = 6;
    fix_tube(&g_fix, n, 0.012, 0.25, rings, 0);
    ENSURE(load_defects(fix_write(&g_fix, "tube.obj"), NULL, &d, NULL) == 0);
    ENSURE(!mesh_defects_any(&d) && d.closed && d.shells == 1);
    /* holes: two side quads (4 triangles) out: a hole of 2x2 quads? no: two separate quads,
     * each leaves its 4 edges open */
    fix_tube(&g_fix, n, 0.012, 0.25, rings, 0);
    fix_cut(&g_fix, 2 * n * 2 + 4, 2); /* one quad of ring 2 */
    fix_cut(&g_fix, 0, 2);             /* one quad of ring 0 */
    ENSURE(load_defects(fix_write(&g_fix, "holes.obj"), NULL, &d, NULL) == 0);
    ENSURE(d.boundary_edges == 8 && d.nonmanifold_edges == 0 && !d.closed && mesh_defects_any(&d));
    /* non-manifold: a fin on one edge: that edge has 3 uses, the fin's two others 1 each */
    fix_tube(&g_fix, n, 0.012, 0.25, rings, 0);
    fix_fin(&g_fix);
    ENSURE(load_defects(fix_write(&g_fix, "fin.obj"), NULL, &d, NULL) == 0);
    ENSURE(d.nonmanifold_edges == 1 && d.boundary_edges == 2);
    /* a duplicated shell: every edge used 4 times, every triangle repeated */
    fix_tube(&g_fix, n, 0.012, 0.25, rings, 0);
    int nt = g_fix.nt, ne = 3 * nt / 2;
    fix_double(&g_fix);
    ENSURE(load_defects(fix_write(&g_fix, "double.obj"), NULL, &d, NULL) == 0);
    ENSURE(d.nonmanifold_edges == (size_t)ne && d.duplicate_triangles == (size_t)nt && d.boundary_edges == 0);
    char text[512];
    mesh_defects_text(&d, text, sizeof text);
    ENSURE(strstr(text, "non-manifold") && strstr(text, "duplicated"));
    /* two separate closed pieces are two shells and no defect (a hand may be several bones) */
    fix_box(&g_fix, (double[3]){0, 0, 0}, (double[3]){0.01, 0.01, 0.01});
    Fixture *two = &g_fix;
    int base = two->nv;
    for (int i = 0; i < 8; i++) fix_vertex(two, two->v[3 * i] + 0.05, two->v[3 * i + 1], two->v[3 * i + 2]);
    for (int k = 0; k < 12; k++) fix_tri(two, two->t[3 * k] + base, two->t[3 * k + 1] + base, two->t[3 * k + 2] + base);
    ENSURE(load_defects(fix_write(two, "two_boxes.obj"), NULL, &d, NULL) == 0);
    ENSURE(d.shells == 2 && !mesh_defects_any(&d));
    return 0;
}

/* ---- 2. convex hull mass properties against closed forms ---------------------------- */

static int test_hull_closed_form(void) {
    const double a = 0.0390625, b = 0.25, c = 0.03125, rho = 1900; /* exact in float (assimp reads floats) */
    const double lo[3] = {-0.5 * a, -b, -0.5 * c}, hi[3] = {0.5 * a, 0, 0.5 * c};
    /* an open box (its top face missing): the hull of its vertices is the whole box */
    fix_box(&g_fix, lo, hi);
    fix_cut(&g_fix, 6, 2); /* face {2,6,7,3}: y = hi */
    Mesh m, h;
    MeshDefects d;
    ENSURE(load_defects(fix_write(&g_fix, "open_box.obj"), NULL, &d, &m) == 0);
    ENSURE(d.boundary_edges == 4);
    char err[512];
    ENSURE(hull_of_mesh(&m, &h, err, sizeof err) == 0);
    ENSURE(h.ntriangles == 12 && h.nvertices == 8); /* Qt triangulates each face in two */
    ENSURE(mesh_check_solid(&h, err, sizeof err) == 0);
    dInitODE2(0);
    MassProps p;
    ENSURE(massprops_from_mesh(&h, rho, &p, err, sizeof err) == 0);
    double M = rho * a * b * c;
    ENSURE_REL(p.mass, M, 1e-12);
    ENSURE_NEAR(p.com[0], 0, 1e-12);
    ENSURE_NEAR(p.com[1], -0.5 * b, 1e-12);
    ENSURE_NEAR(p.com[2], 0, 1e-12);
    ENSURE_REL(p.inertia[0], M / 12 * (b * b + c * c), 1e-9);
    ENSURE_REL(p.inertia[1], M / 12 * (a * a + c * c), 1e-9);
    ENSURE_REL(p.inertia[2], M / 12 * (a * a + b * b), 1e-9);
    ENSURE_NEAR(p.inertia[3], 0, 1e-15);
    mesh_free(&h);
    mesh_free(&m);
    /* a regular 12-gon prism with holes and a fin: its hull is the prism (the fin's apex lies
     * outside, so it is dropped here: fin below the hull is tested by the tube's volume) */
    const int n = 12;
    const double r = 0.012, L = 0.25;
    fix_tube(&g_fix, n, r, L, 4, 0);
    fix_cut(&g_fix, 10, 3);
    ENSURE(load_defects(fix_write(&g_fix, "holey_tube.obj"), NULL, &d, &m) == 0);
    ENSURE(d.boundary_edges > 0);
    ENSURE(hull_of_mesh(&m, &h, err, sizeof err) == 0);
    ENSURE(massprops_from_mesh(&h, rho, &p, err, sizeof err) == 0);
    double area = 0.5 * n * r * r * sin(2 * ELBOW_PI / n);
    /* the vertices went through float: 1e-6 */
    ENSURE_REL(p.mass, rho * area * L, 1e-6);
    ENSURE_NEAR(p.com[1], -0.5 * L, 1e-8);
    /* about the long axis: a regular n-gon's polar moment = M r^2 (1 + 2 cos^2(pi/n)) / 6 */
    double Mp = rho * area * L, cpn = cos(ELBOW_PI / n);
    ENSURE_REL(p.inertia[1], Mp * r * r * (1 + 2 * cpn * cpn) / 6, 1e-6);
    mesh_free(&h);
    mesh_free(&m);
    /* four coplanar points: Qhull's error, not a crash */
    fix_box(&g_fix, lo, hi);
    g_fix.nt = 2; /* one face only: 4 coplanar vertices referenced */
    ENSURE(load_defects(fix_write(&g_fix, "flat.obj"), NULL, &d, &m) == 0);
    ENSURE(hull_of_mesh(&m, &h, err, sizeof err) != 0 && strstr(err, "convex hull"));
    ENSURE(h.vertices == NULL);
    mesh_free(&m);
    dCloseODE();
    return 0;
}

/* ---- the synthetic arm: box bones, so distances are exact ------------------------------- */

static const char *g_arm_meshes[3];
static void make_arm_meshes(void) {
    if (g_arm_meshes[0]) return;
    fix_box(&g_fix, (double[3]){-0.02, 0.0, -0.02}, (double[3]){0.02, 0.3, 0.02});
    g_arm_meshes[0] = fix_write(&g_fix, "arm_humerus.obj");
    fix_box(&g_fix, (double[3]){-0.015, -0.24, -0.02}, (double[3]){0.015, 0.0, 0.0});
    g_arm_meshes[1] = fix_write(&g_fix, "arm_ulna.obj");
    fix_box(&g_fix, (double[3]){-0.01, -0.24, 0.005}, (double[3]){0.01, -0.01, 0.025});
    g_arm_meshes[2] = fix_write(&g_fix, "arm_radius.obj");
}

/* a scene of the synthetic arm with `extra` appended under model: (muscles) and `tail` at the
 * top level; returns its path */
static const char *arm_scene(const char *name, const char *elbow_extra, const char *muscles, const char *tail) {
    make_arm_meshes();
    static char text[8192];
    snprintf(text, sizeof text,
             "model:\n"
             "  bodies:\n"
             "    humerus: {mesh: %s, mass: 2.0, com: [0, 0.15, 0], inertia: [0.015, 0.0005, 0.015, 0, 0, 0]}\n"
             "    ulna: {mesh: %s, mass: 0.6, com: [0, -0.12, -0.01], inertia: [0.003, 0.0002, 0.003, 0, 0, 0]}\n"
             "    radius: {mesh: %s, mass: 0.6, com: [0, -0.125, 0.015], inertia: [0.003, 0.0002, 0.003, 0, 0, 0]}\n"
             "    hand: {weld_to: radius, mass: 0.45, com: [0, -0.3, 0.01], inertia: [0.0009, 0.0005, 0.0013, 0, 0, 0]}\n"
             "  elbow:\n"
             "    humerus: humerus\n    ulna: ulna\n    radius: radius\n"
             "    trochlea: [0, 0, -0.010]\n    capitulum: [0, 0, 0.012]\n%s"
             "    mesh_pronation_deg: -90\n"
             "  muscles:\n%s"
             "experiment: {duration: 0.01, initial: {flexion_deg: 30, pronation_deg: 0}}\n%s",
             g_arm_meshes[0], g_arm_meshes[1], g_arm_meshes[2],
             elbow_extra ? elbow_extra : "    druj: [0, -0.228, -0.004]\n", muscles, tail ? tail : "");
    return write_text(name, text);
}

/* a straight two-point muscle from the humerus's anterior face to the radius */
#define ARM_MUSCLE                                                                           \
    "    m1:\n"                                                                               \
    "      path: [{body: humerus, point: [0.02, 0.2, 0]}, {body: radius, point: [0.01, -0.15, 0.015]}]\n"

static int count_warnings(const ElbowModel *m, const char *needle) {
    int n = 0;
    for (int i = 0; i < m->nwarnings; i++) n += strstr(m->warnings[i], needle) != NULL;
    return n;
}

static int load(const char *scene, const char *const *ov, int nov, ElbowModel *m, ElbowError *err) {
    memset(err, 0, sizeof *err);
    return run_load_model(scene, ov, nov, m, err);
}

/* ---- 3. open meshes: drawn with explicit mass, refused for mass, all bodies at once ----- */

static int test_open_meshes_accepted_or_refused_all_at_once(void) {
    fix_tube(&g_fix, 12, 0.012, 0.25, 6, 0);
    fix_cut(&g_fix, 30, 2);
    fix_fin(&g_fix);
    const char *ulna = fix_write(&g_fix, "open_ulna.obj");
    fix_tube(&g_fix, 10, 0.01, 0.23, 5, 0);
    fix_double(&g_fix);
    const char *radius = fix_write(&g_fix, "double_radius.obj");
    char text[4096];
    /* density on both defective meshes: refused, both named, with the three options */
    snprintf(text, sizeof text,
             "model:\n  bodies:\n"
             "    humerus: {mass: 2.0, com: [0, 0.15, 0], inertia: [0.015, 0.0005, 0.015, 0, 0, 0]}\n"
             "    ulna: {mesh: %s, density: 1900}\n"
             "    radius: {mesh: %s, density: 1900, translation: [0, 0, 0.015]}\n"
             "  elbow: {humerus: humerus, ulna: ulna, radius: radius, trochlea: [0, 0, -0.01], capitulum: [0, 0, 0.012],\n"
             "          druj: [0, -0.228, -0.004]}\n",
             ulna, radius);
    const char *scene = write_text("open_density.yaml", text);
    ElbowModel *m = calloc(1, sizeof *m);
    ElbowError err;
    ENSURE(m);
    ENSURE(load(scene, NULL, 0, m, &err) == ELBOW_EXIT_MESH);
    ENSURE(strstr(err.msg, "2 bodies cannot be used") && strstr(err.msg, "body 'ulna'") && strstr(err.msg, "body 'radius'"));
    ENSURE(strstr(err.msg, "6 boundary edge(s)") && strstr(err.msg, "1 edge(s) shared by more than two"));
    ENSURE(strstr(err.msg, "duplicated: 120 triangle(s)"));
    ENSURE(strstr(err.msg, "give mass, com and inertia") && strstr(err.msg, "mass_from: convex_hull") &&
           strstr(err.msg, "repair the mesh"));
    model_free(m);
    /* explicit mass on both: accepted, one warning per body counting its defects */
    snprintf(text, sizeof text,
             "model:\n  bodies:\n"
             "    humerus: {mass: 2.0, com: [0, 0.15, 0], inertia: [0.015, 0.0005, 0.015, 0, 0, 0]}\n"
             "    ulna: {mesh: %s, mass: 0.6, com: [0, -0.12, 0], inertia: [0.003, 0.0002, 0.003, 0, 0, 0]}\n"
             "    radius: {mesh: %s, mass: 0.6, com: [0, -0.12, 0.015], inertia: [0.003, 0.0002, 0.003, 0, 0, 0],\n"
             "             translation: [0, 0, 0.015]}\n"
             "  elbow: {humerus: humerus, ulna: ulna, radius: radius, trochlea: [0, 0, -0.01], capitulum: [0, 0, 0.012],\n"
             "          druj: [0, -0.228, -0.004]}\n",
             ulna, radius);
    scene = write_text("open_explicit.yaml", text);
    model_init(m);
    ENSURE(load(scene, NULL, 0, m, &err) == 0);
    ENSURE(count_warnings(m, "not a closed solid") == 2 && count_warnings(m, "boundary edge") == 1 &&
           count_warnings(m, "duplicated: 120") == 1);
    ENSURE(m->own_mass[1].mass == 0.6);
    model_free(m);
    /* mass_from: convex_hull with density: accepted, mass from the hull (the closed-form prism
     * of the 12-gon tube: the fin's apex lies 0.01 m out, so the hull is larger than the tube) */
    snprintf(text, sizeof text,
             "model:\n  bodies:\n"
             "    humerus: {mass: 2.0, com: [0, 0.15, 0], inertia: [0.015, 0.0005, 0.015, 0, 0, 0]}\n"
             "    ulna: {mesh: %s, density: 1900, mass_from: convex_hull}\n"
             "    radius: {mesh: %s, mass: 0.6, mass_from: convex_hull, translation: [0, 0, 0.015]}\n"
             "  elbow: {humerus: humerus, ulna: ulna, radius: radius, trochlea: [0, 0, -0.01], capitulum: [0, 0, 0.012],\n"
             "          druj: [0, -0.228, -0.004]}\n",
             ulna, radius);
    scene = write_text("open_hull.yaml", text);
    model_init(m);
    ENSURE(load(scene, NULL, 0, m, &err) == 0);
    ENSURE(count_warnings(m, "mass properties from its convex hull") == 2);
    double tube_mass = 1900 * 0.5 * 12 * 0.012 * 0.012 * sin(2 * ELBOW_PI / 12) * 0.25;
    ENSURE(m->own_mass[1].mass > tube_mass && m->own_mass[1].mass < 1.3 * tube_mass);
    ENSURE(m->own_mass[2].mass == 0.6);
    BodyReport br;
    model_report_body(m, 1, &br);
    ENSURE(br.mass_source == REPORT_HULL && br.volume_source == REPORT_HULL && br.inertia_source == REPORT_HULL);
    ENSURE_REL(br.volume * 1900, m->own_mass[1].mass, 1e-6); /* divergence theorem vs ODE's integration */
    model_report_body(m, 2, &br);
    ENSURE(br.mass_source == REPORT_EXPLICIT && br.com_source == REPORT_HULL);
    /* a duplicated radius's hull is the tube itself: its COM sits on the tube's axis */
    ENSURE_NEAR(br.com[1], -0.115, 1e-7); /* float vertices */
    model_free(m);
    free(m);
    return 0;
}

/* ---- 4. millimetres, a rotated and offset frame, a scaled and bent bone -------------- */

static int test_units_frames_and_bent_bone(void) {
    /* the same bent, scaled tube in metres and, rotated and offset, in millimetres: placed back
     * by scale/rotation/translation it has the same mass properties and the report guesses mm */
    const double bend = 0.5, L = 0.26, r = 0.011;
    fix_tube(&g_fix, 16, r, L, 12, bend);
    fix_transform(&g_fix, 1.1, (double[3]){0, 0, 0}, (double[3]){0, 0, 0}); /* scaled 1.1 */
    const char *metres = fix_write(&g_fix, "bent_m.obj");
    /* in the file: mm, then rotated by R and offset by t; placement undoes it: p = R^T (x - t) */
    const double rot[3] = {0, 0, 90}, t[3] = {40, -5, 12};
    fix_transform(&g_fix, 1000, rot, t);
    const char *mm = fix_write(&g_fix, "bent_mm_rotated.obj");
    Mesh a, b;
    MeshDefects d;
    ENSURE(load_defects(metres, NULL, &d, &a) == 0 && !mesh_defects_any(&d));
    /* R = Rz(90): R^T = Rz(-90); translation -R^T t scaled: placement is R' (s x) + t' */
    MeshPlacement pl = mesh_placement_default();
    pl.scale = 0.001;
    pl.rotation_deg[2] = -90;
    double Rt[9], tt[3] = {-0.040, 0.005, -0.012}, tp[3];
    m3_from_xyz_body(Rt, 0, 0, DEG2RAD(-90));
    m3_mulv(tp, Rt, tt);
    v3_copy(pl.translation, tp);
    ENSURE(load_defects(mm, &pl, &d, &b) == 0 && !mesh_defects_any(&d));
    dInitODE2(0);
    MassProps pa, pb;
    char err[512];
    ENSURE(massprops_from_mesh(&a, 1900, &pa, err, sizeof err) == 0);
    ENSURE(massprops_from_mesh(&b, 1900, &pb, err, sizeof err) == 0);
    dCloseODE();
    /* both files went through float (assimp), the millimetre one rotated and offset first */
    ENSURE_REL(pb.mass, pa.mass, 1e-6);
    for (int k = 0; k < 3; k++) ENSURE_NEAR(pb.com[k], pa.com[k], 1e-7);
    for (int k = 0; k < 6; k++) ENSURE_NEAR(pb.inertia[k], pa.inertia[k], 1e-6 * fabs(pa.inertia[1]) + 1e-12);
    /* the bend moved the COM off the straight axis (x > 0): the fixture is really bent */
    ENSURE(pa.com[0] > 0.005);
    mesh_free(&a);
    mesh_free(&b);
    /* through a scene: the millimetre file without scale gets the unit warning and the report
     * guesses mm; with the placement it reports mm and a matching scale */
    char text[2048];
    snprintf(text, sizeof text,
             "model:\n  bodies:\n"
             "    humerus: {mass: 2.0, com: [0, 0.15, 0], inertia: [0.015, 0.0005, 0.015, 0, 0, 0]}\n"
             "    ulna: {mesh: %s, density: 1900, scale: 0.001, rotation_deg: [0, 0, -90], translation: [%.17g, %.17g, %.17g]}\n"
             "    radius: {mass: 0.6, com: [0, -0.12, 0.015], inertia: [0.003, 0.0002, 0.003, 0, 0, 0]}\n"
             "  elbow: {humerus: humerus, ulna: ulna, radius: radius, trochlea: [0, 0, -0.01], capitulum: [0, 0, 0.012],\n"
             "          druj: [0, -0.228, -0.004]}\n",
             mm, tp[0], tp[1], tp[2]);
    ElbowModel *m = calloc(1, sizeof *m);
    ElbowError e;
    ENSURE(m);
    ENSURE(load(write_text("bent_mm.yaml", text), NULL, 0, m, &e) == 0);
    BodyReport br;
    model_report_body(m, 1, &br);
    ENSURE(!strcmp(br.unit_guess, "mm") && br.scale_matches && br.mass_source == REPORT_MESH);
    ENSURE_REL(br.mass, pa.mass, 1e-6);
    model_free(m);
    const char *ov[] = {"model.bodies.ulna.scale=1"};
    model_init(m);
    ENSURE(load(write_text("bent_mm_noscale.yaml", text), ov, 1, m, &e) == 0);
    ENSURE(count_warnings(m, "millimetres") == 1);
    model_report_body(m, 1, &br);
    ENSURE(!strcmp(br.unit_guess, "mm") && !br.scale_matches);
    model_free(m);
    free(m);
    return 0;
}

/* ---- 5. the segment-mass check (de Leva 1996) ------------------------------------------ */

static int test_segment_masses(void) {
    ElbowModel *m = calloc(1, sizeof *m);
    ElbowError e;
    ENSURE(m);
    /* the shipped model: de Leva's male fractions of 75 kg, quiet */
    ENSURE(load("scenes/elbow.yaml", NULL, 0, m, &e) == 0);
    SegmentReport seg[3];
    ENSURE(model_report_segments(m, seg) == 3);
    ENSURE_NEAR(seg[0].expected_male, 0.0271 * 75, 1e-12);
    ENSURE_NEAR(seg[1].mass, 1.215, 1e-12);
    ENSURE_NEAR(seg[2].expected_female, 0.0056 * 75, 1e-12);
    ENSURE(count_warnings(m, "segment ") == 0);
    model_free(m);
    /* the ulna: density 1900 on the bone meshes gives a forearm far below 0.3x: warned */
    char cwd[512], text[2048];
    ENSURE(getcwd(cwd, sizeof cwd));
    snprintf(text, sizeof text,
             "model:\n  bodies:\n"
             "    humerus: {mass: 2.0325, com: [0, 0.116, -0.005], inertia: [0.011946, 0.004121, 0.013409, 0, 0, 0]}\n"
             "    ulna: {mesh: %s/meshes/ulna.obj, density: 1900}\n"
             "    radius: {mesh: %s/meshes/radius.obj, density: 1900}\n"
             "    hand: {mass: 0.4575, com: [0, -0.323, 0.008], inertia: [0.000892, 0.000547, 0.00134, 0, 0, 0], weld_to: radius}\n"
             "  elbow: {humerus: humerus, ulna: ulna, radius: radius, trochlea: [0, 0, -0.01], capitulum: [0, 0, 0.012],\n"
             "          druj: [0, -0.228, -0.004], mesh_pronation_deg: -90}\n",
             cwd, cwd);
    model_init(m);
    ENSURE(load(write_text("density_bones.yaml", text), NULL, 0, m, &e) == 0);
    ENSURE(m->own_mass[1].mass < 0.1); /* the 0.075 kg ulna */
    ENSURE(count_warnings(m, "segment forearm ('ulna' + 'radius')") == 1);
    ENSURE(count_warnings(m, "segment upper_arm") == 0 && count_warnings(m, "segment hand") == 0);
    model_free(m);
    /* and a 10x heavier arm for a 75 kg subject, or the shipped arm for a 15 kg one */
    const char *ov2[] = {"model.body_mass_kg=15"};
    model_init(m);
    ENSURE(load("scenes/elbow.yaml", ov2, 1, m, &e) == 0);
    ENSURE(count_warnings(m, "segment ") == 3 && count_warnings(m, "body mass of 15 kg") == 3);
    model_free(m);
    free(m);
    return 0;
}

/* ---- 6. misplacement warnings: each fires on a crafted case ---------------------------- */

static int test_point_triangle_distance(void) {
    const double a[3] = {0, 0, 0}, b[3] = {1, 0, 0}, c[3] = {0, 1, 0};
    double q[3];
    ENSURE_NEAR(check_point_triangle_distance((double[3]){0.2, 0.2, 0.5}, a, b, c, q), 0.5, 1e-15); /* face */
    ENSURE_NEAR(q[0], 0.2, 1e-15);
    ENSURE_NEAR(check_point_triangle_distance((double[3]){-1, -1, 0}, a, b, c, q), sqrt(2), 1e-15); /* vertex a */
    ENSURE_NEAR(check_point_triangle_distance((double[3]){2, 0, 0}, a, b, c, q), 1, 1e-15);         /* vertex b */
    ENSURE_NEAR(check_point_triangle_distance((double[3]){0.5, -2, 0}, a, b, c, q), 2, 1e-15);      /* edge ab */
    ENSURE_NEAR(check_point_triangle_distance((double[3]){-3, 0.5, 0}, a, b, c, q), 3, 1e-15);      /* edge ac */
    ENSURE_NEAR(check_point_triangle_distance((double[3]){1, 1, 0}, a, b, c, q), sqrt(0.5), 1e-15); /* edge bc */
    return 0;
}

/* the synthetic arm's muscle with its origin and insertion and a wrap line ("" = none) */
static const char *arm_muscle(const char *origin, const char *insertion, const char *wrap) {
    static char text[1024];
    snprintf(text, sizeof text,
             "    m1:\n      path: [{body: humerus, point: %s}, {body: radius, point: %s}]\n%s%s%s", origin, insertion,
             wrap[0] ? "      wrap: [" : "", wrap, wrap[0] ? "]\n" : "");
    return text;
}
#define ORIGIN "[0.02, 0.2, 0]"
#define INSERTION "[0.01, -0.15, 0.015]"
#define WRAP_OK "{body: humerus, center: [0, 0.05, 0], axis: [0, 0, 1], radius: 0.02, after_point: 0}"

static int test_warnings_fire_on_crafted_cases(void) {
    ElbowModel *m = calloc(1, sizeof *m);
    ElbowError e;
    ENSURE(m);
    /* the synthetic arm as built: quiet */
    const char *quiet = arm_scene("arm.yaml", NULL, arm_muscle(ORIGIN, INSERTION, WRAP_OK), NULL);
    ENSURE(load(quiet, NULL, 0, m, &e) == 0);
    for (int i = 0; i < m->nwarnings; i++) fprintf(stderr, "  unexpected: %s\n", m->warnings[i]);
    ENSURE(m->nwarnings == 0);
    model_free(m);
    /* a muscle point 8 mm off the humerus's face: 8.0 mm named */
    const char *far = arm_scene("arm_far.yaml", NULL, arm_muscle("[0.028, 0.2, 0]", INSERTION, WRAP_OK), NULL);
    model_init(m);
    ENSURE(load(far, NULL, 0, m, &e) == 0);
    ENSURE(m->nwarnings == 1 && count_warnings(m, "muscle 'm1' path[0] (origin) on 'humerus': 8.0 mm from the bone's surface") == 1);
    model_free(m);
    /* ... quiet with a 10 mm threshold */
    const char *ov1b[] = {"model.checks.point_to_bone_mm=10"};
    model_init(m);
    ENSURE(load(far, ov1b, 1, m, &e) == 0 && m->nwarnings == 0);
    model_free(m);
    /* a wrap cylinder 30 mm out in front of the humerus */
    const char *wout = arm_scene("arm_wrap_out.yaml", NULL,
                                 arm_muscle(ORIGIN, INSERTION,
                                            "{body: humerus, center: [0.06, 0.05, 0], axis: [0, 0, 1], radius: 0.01, after_point: 0}"),
                                 NULL);
    model_init(m);
    ENSURE(load(wout, NULL, 0, m, &e) == 0);
    ENSURE(m->nwarnings == 1 && count_warnings(m, "wrap[0] (cylinder on 'humerus'): its surface is 30.0 mm from the bone") == 1);
    model_free(m);
    /* a sphere inside the bone, too small to reach its surface: 5 mm radius at the shaft's
     * centre, 20 mm from the faces -> 15 mm gap */
    const char *win = arm_scene("arm_wrap_in.yaml", NULL,
                                arm_muscle(ORIGIN, INSERTION,
                                           "{kind: sphere, body: humerus, center: [0, 0.15, 0], radius: 0.005, after_point: 0}"),
                                NULL);
    model_init(m);
    ENSURE(load(win, NULL, 0, m, &e) == 0);
    ENSURE(m->nwarnings == 1 && count_warnings(m, "(sphere on 'humerus'): its surface is 15.0 mm") == 1);
    model_free(m);
    /* a DRUJ 57 mm off the ulna (and 82 mm from the radius) */
    const char *druj = arm_scene("arm_druj.yaml", "    druj: [0, -0.228, -0.077]\n", arm_muscle(ORIGIN, INSERTION, ""), NULL);
    model_init(m);
    ENSURE(load(druj, NULL, 0, m, &e) == 0);
    ENSURE(count_warnings(m, "model.elbow.druj: the joint centre is 57.0 mm from the surface of 'ulna'") == 1);
    ENSURE(count_warnings(m, "model.elbow.druj") == 2 && m->nwarnings == 2);
    model_free(m);
    /* the radius drawn neutral (distal end in front of the ulnar head) but declared supinated */
    fix_box(&g_fix, (double[3]){0.005, -0.24, -0.014}, (double[3]){0.025, -0.01, 0.006});
    const char *neutral = fix_write(&g_fix, "arm_radius_neutral.obj");
    char setmesh[400];
    snprintf(setmesh, sizeof setmesh, "model.bodies.radius.mesh=%s", neutral);
    const char *crossed = arm_scene("arm_crossed.yaml", NULL, arm_muscle(ORIGIN, "[0.025, -0.15, 0]", ""), NULL);
    const char *ov3[] = {setmesh};
    model_init(m);
    ENSURE(load(crossed, ov3, 1, m, &e) == 0);
    ENSURE(m->nwarnings == 1);
    ENSURE(count_warnings(m, "mesh_pronation_deg: -90 deg is declared, but the radius mesh is drawn at about") == 1);
    ENSURE(count_warnings(m, "lies anterior of the ulnar head") == 1);
    model_free(m);
    const char *ov3b[] = {setmesh, "model.elbow.mesh_pronation_deg=0"};
    model_init(m);
    ENSURE(load(crossed, ov3b, 2, m, &e) == 0);
    ENSURE(m->nwarnings == 0);
    model_free(m);
    /* a hill-flv muscle whose tendon slack length is far too short: named before step 1 */
    char hm[1200];
    snprintf(hm, sizeof hm, "%s      law: hill-flv\n      excitation: 0.01\n"
                            "      hill_flv: {optimal_fiber_length: 0.1, tendon_slack_length: 0.05}\n",
             arm_muscle(ORIGIN, INSERTION, ""));
    const char *hill = arm_scene("arm_hill.yaml", NULL, hm, NULL);
    model_init(m);
    ENSURE(load(hill, NULL, 0, m, &e) == 0);
    ENSURE(m->nwarnings == 1);
    ENSURE(count_warnings(m, "muscle 'm1': at the initial pose (flexion 30, pronation 0 deg) its passive force is") == 1);
    ENSURE(count_warnings(m, "the tendon slack length is likely too short") == 1);
    model_free(m);
    /* ... and quiet once the slack is fitted there */
    const char *ov4[] = {"model.muscles.m1.hill_flv.tendon_slack_length=auto", "model.muscles.m1.slack_pose_deg=[30, 0]"};
    model_init(m);
    ENSURE(load(hill, ov4, 2, m, &e) == 0);
    ENSURE(m->nwarnings == 0);
    model_free(m);
    free(m);
    return 0;
}

/* ---- 7. the shipped model is quiet ----------------------------------------------------- */

static int test_shipped_model_quiet(void) {
    const char *scenes[] = {"scenes/elbow.yaml", "scenes/elbow_hill.yaml", "scenes/combined.yaml",
                            "scenes/biceps_impulse.yaml"};
    ElbowModel *m = calloc(1, sizeof *m);
    ElbowError e;
    ENSURE(m);
    for (int s = 0; s < 4; s++) {
        model_init(m);
        ENSURE(load(scenes[s], NULL, 0, m, &e) == 0);
        /* not one warning: every origin and insertion within 5 mm of its bone, every via point
         * within 25 mm (tools/meshgen.c shapes the bones where the paths attach) */
        for (int i = 0; i < m->nwarnings; i++) fprintf(stderr, "  %s: %s\n", scenes[s], m->warnings[i]);
        ENSURE(m->nwarnings == 0);
        model_free(m);
    }
    /* the measured mesh pronation follows the kinematics' sign: the shipped radius mesh turned
     * by the arm's own kinematics to pronation p measures p */
    model_init(m);
    ENSURE(load("scenes/elbow.yaml", NULL, 0, m, &e) == 0);
    double p0;
    ENSURE(check_mesh_pronation(m, &p0) == 0);
    ENSURE_NEAR(RAD2DEG(p0), -90, 15);
    Mesh *rm = &m->meshes[m->elbow.radius];
    double *ref = malloc(sizeof(double) * 3 * (size_t)rm->nvertices);
    ENSURE(ref);
    memcpy(ref, rm->vertices, sizeof(double) * 3 * (size_t)rm->nvertices);
    for (int deg = -60; deg <= 90; deg += 50) {
        ArmPose pose;
        kinematics_pose(m, 0, DEG2RAD(deg), 0, 0, &pose);
        for (int i = 0; i < rm->nvertices; i++) {
            m3_mulv(&rm->vertices[3 * i], pose.R[m->elbow.radius], &ref[3 * i]);
            v3_add(&rm->vertices[3 * i], &rm->vertices[3 * i], pose.t[m->elbow.radius]);
        }
        double p;
        ENSURE(check_mesh_pronation(m, &p) == 0);
        ENSURE_NEAR(RAD2DEG(p) - RAD2DEG(p0), deg - (-90), 1e-6);
    }
    free(ref);
    model_free(m);
    free(m);
    return 0;
}

/* ---- 8. lengths against an independent computation --------------------------------- */

/* rotation of p about the unit axis u through o by angle a (Rodrigues), written out here */
static void rodrigues(double out[3], const double p[3], const double o[3], const double u[3], double a) {
    double r[3], c[3];
    v3_sub(r, p, o);
    v3_cross(c, u, r);
    double d = v3_dot(u, r);
    for (int k = 0; k < 3; k++) out[k] = o[k] + r[k] * cos(a) + c[k] * sin(a) + u[k] * d * (1 - cos(a));
}

static int test_lengths_independent(void) {
    ElbowModel *m = calloc(1, sizeof *m);
    ElbowError e;
    ENSURE(m);
    const char *scene = arm_scene("arm_lengths.yaml", NULL,
                                  ARM_MUSCLE "      law: degroote\n      excitation: 0.1\n"
                                             "      degroote: {optimal_fiber_length: 0.12, tendon_slack_length: 0.2, pennation_deg: 10}\n",
                                  NULL);
    ENSURE(load(scene, NULL, 0, m, &e) == 0);
    RunPoseRange range[2];
    ENSURE(run_parse_pose("flexion=0:150:15,pronation=20", m, range, &e) == 0);
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    ENSURE(f);
    ENSURE(run_lengths_table(m, range, f, &e) == 0);
    fclose(f);
    /* independent: the radius point turned about U->C by (pronation - mesh pronation), then
     * the forearm about T->C by flexion; the humerus point stays */
    const double T[3] = {0, 0, -0.010}, C[3] = {0, 0, 0.012}, U[3] = {0, -0.228, -0.004};
    double uf[3], up[3];
    v3_sub(uf, C, T);
    v3_normalize(uf);
    v3_sub(up, C, U);
    v3_normalize(up);
    const double h[3] = {0.02, 0.2, 0}, rp[3] = {0.01, -0.15, 0.015};
    int rows = 0, taut = 0;
    for (char *line = strtok(buf, "\n"); line; line = strtok(NULL, "\n")) {
        if (line[0] == '#' || !strncmp(line, "flexion_deg", 11)) continue;
        double fl, pr, path, fib, ten, norm;
        char name[64], law[64];
        ENSURE(sscanf(line, "%lf,%lf,%63[^,],%63[^,],%lf,%lf,%lf,%lf", &fl, &pr, name, law, &path, &fib, &ten, &norm) == 8);
        ENSURE(!strcmp(name, "m1") && !strcmp(law, "degroote"));
        ENSURE_NEAR(fl, 15.0 * rows, 1e-9);
        ENSURE_NEAR(pr, 20.0, 1e-12);
        double a[3], b[3];
        rodrigues(a, rp, C, up, DEG2RAD(pr - (-90)));
        rodrigues(b, a, T, uf, DEG2RAD(fl));
        double L = v3_dist(b, h);
        ENSURE_NEAR(path, L, 1e-6);
        /* rigid tendon, fibre at its pennation: lm = sqrt((L - lts)^2 + (lopt sin a0)^2) */
        double hh = 0.12 * sin(DEG2RAD(10));
        double lm = L > 0.2 ? sqrt((L - 0.2) * (L - 0.2) + hh * hh) : hh; /* slack: unstretched */
        ENSURE_NEAR(fib, lm, 1e-6);
        ENSURE_NEAR(ten, L > 0.2 ? 0.2 : L, 1e-6);
        taut += L > 0.2;
        ENSURE_NEAR(norm, lm / 0.12, 1e-5);
        rows++;
    }
    ENSURE(rows == 11 && taut > 2 && taut < 11); /* both regimes seen */
    free(buf);
    /* bad poses are usage errors */
    ENSURE(run_parse_pose("flexion=90,pronation", m, range, &e) == ELBOW_EXIT_USAGE);
    ENSURE(run_parse_pose("flexion=90:0:10", m, range, &e) == ELBOW_EXIT_USAGE);
    ENSURE(run_parse_pose("elbow=3", m, range, &e) == ELBOW_EXIT_USAGE);
    ENSURE(run_parse_pose("pronation=-30", m, range, &e) == 0 && range[0].lo == m->experiment.initial_flexion &&
           range[1].lo == DEG2RAD(-30));
    model_free(m);
    free(m);
    return 0;
}

/* ---- 9. tendon_slack_length: auto ------------------------------------------------------ */

static int test_auto_slack(void) {
    ElbowModel *m = calloc(1, sizeof *m);
    ElbowError e;
    ENSURE(m);
    const char *scene = arm_scene(
        "arm_auto.yaml", NULL,
        ARM_MUSCLE "      law: hill-flv\n      excitation: 0.1\n      slack_pose_deg: [60, 10]\n"
                   "      hill_flv: {optimal_fiber_length: 0.11, tendon_slack_length: auto, pennation_deg: 12}\n"
                   "    m2:\n"
                   "      path: [{body: humerus, point: [0.02, 0.25, 0.01]}, {body: ulna, point: [0.015, -0.05, -0.01]}]\n"
                   "      law: degroote\n      excitation: 0.1\n"
                   "      degroote: {optimal_fiber_length: 0.09, tendon_slack_length: auto}\n",
        NULL);
    ENSURE(load(scene, NULL, 0, m, &e) == 0);
    /* at each muscle's reference pose (m2: the default, flexion 90, pronation 0) the fibre is at
     * its optimal length by the law's own function */
    MuscleLengths l[2];
    ENSURE(check_muscle_lengths(m, DEG2RAD(60), DEG2RAD(10), l, &e) == 0);
    HillFlvResult hr = hill_flv_rigid(&m->muscles[0].hill_flv, l[0].path_length, 0, 0.1);
    ENSURE_NEAR(hr.fiber_length_norm, 1.0, 1e-12);
    ENSURE_NEAR(l[0].fiber_length_norm, 1.0, 1e-12);
    ENSURE(m->muscles[0].hill_flv.tendon_slack_length > 0.05 && m->muscles[0].hill_flv.tendon_slack_auto == 1);
    ENSURE(check_muscle_lengths(m, DEG2RAD(90), 0, l, &e) == 0);
    DeGrooteResult dr = degroote_rigid(&m->muscles[1].degroote, l[1].path_length, 0, 0.1);
    ENSURE_NEAR(dr.fiber_length_norm, 1.0, 1e-12);
    /* elsewhere it is not (the fit is at the stated pose, not everywhere) */
    ENSURE(check_muscle_lengths(m, DEG2RAD(0), 0, l, &e) == 0);
    ENSURE(fabs(l[0].fiber_length_norm - 1.0) > 0.01);
    /* the resolved scene records the fitted numbers, and reads back to the same model */
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    ENSURE(f && scene_write_resolved(m, f) == 0);
    fclose(f);
    ENSURE(strstr(buf, "tendon_slack_length: auto") == NULL);
    char want[64];
    schema_format_double(m->muscles[0].hill_flv.tendon_slack_length, want, sizeof want);
    ENSURE(strstr(buf, want) != NULL);
    const char *resolved = write_text("arm_auto.resolved.yaml", buf);
    free(buf);
    ElbowModel *m2 = calloc(1, sizeof *m2);
    ENSURE(m2);
    ENSURE(load(resolved, NULL, 0, m2, &e) == 0);
    ENSURE(m2->muscles[0].hill_flv.tendon_slack_length == m->muscles[0].hill_flv.tendon_slack_length);
    ENSURE(m2->muscles[1].degroote.tendon_slack_length == m->muscles[1].degroote.tendon_slack_length);
    ENSURE(m2->muscles[0].hill_flv.tendon_slack_auto == 0);
    model_free(m2);
    free(m2);
    model_free(m);
    /* an impossible fit (fibre longer than the path there) is a scene error naming the key */
    const char *ov[] = {"model.muscles.m2.degroote.optimal_fiber_length=1.5"};
    model_init(m);
    ENSURE(load(scene, ov, 1, m, &e) == ELBOW_EXIT_SCENE);
    ENSURE(strstr(e.msg, "model.muscles.m2.degroote.tendon_slack_length: auto"));
    model_free(m);
    /* `auto` is only a word for that key: anywhere else it is the usual type error */
    const char *ov2[] = {"model.muscles.m2.degroote.optimal_fiber_length=auto"};
    model_init(m);
    ENSURE(load(scene, ov2, 1, m, &e) == ELBOW_EXIT_SCENE && strstr(e.msg, "optimal_fiber_length: expected"));
    model_free(m);
    free(m);
    return 0;
}

TEST_MAIN(test_defect_counts, test_hull_closed_form, test_open_meshes_accepted_or_refused_all_at_once,
          test_units_frames_and_bent_bone, test_segment_masses, test_point_triangle_distance,
          test_warnings_fire_on_crafted_cases, test_shipped_model_quiet, test_lengths_independent, test_auto_slack)
