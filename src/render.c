/* render: OSMesa offscreen frames of (const model, const state), PNG writing, ffmpeg video.
 *
 * The only module that includes GL headers. Link only libOSMesa for GL: it
 * exports every gl* symbol, and libGL/libOpenGL linked before it turns each call into a
 * silent no-op, which render_create detects through
 * glGetString(GL_RENDERER) == NULL.
 *
 * Frame pipeline (render_draw): camera from the RenderDef and the state -> clear ->
 * grid -> bones (one display list per mesh, compiled once at render_create, placed with the
 * body's pose; GL rotates the normals with the modelview) -> muscle tubes -> load arrows ->
 * joint axes -> glFinish -> text overlay written into the pixels on the CPU.
 *
 * Speed (llvmpipe, 2 cores, 640x480): the meshes are static in their reference frame, so
 * each is recorded once into a display list (Mesa keeps it as a vertex buffer) and placed per
 * frame by the modelview. Back faces are culled for the bones (model_finalize guarantees
 * closed, counter-clockwise solids) and the muscle tubes, which halves llvmpipe's triangle
 * work. Muscle tubes are generated on the CPU each frame into one glBegin/glEnd batch (a
 * display-list call per segment costs more than the triangles); arrows and axes are unit
 * shapes in display lists, stretched by the modelview (GL_NORMALIZE restores unit normals).
 * Measured with the shipped meshes (19.2k triangles) and nine muscles: ~300-380 frames/s.
 *
 * The OSMesa buffer is bottom-up by default; OSMESA_Y_UP = 0 makes it top row first, the
 * order of render_pixels() and of PNG rows. */
#include "render.h"
#include "frame_writer.h"
#include "scene_schema.h"
#include "interrupt.h"
#include "output.h"

#include <GL/osmesa.h>
#include <png.h>

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <setjmp.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <poll.h>
#include <signal.h>
#include <unistd.h>

#include "kinematics.h"
#include "path.h"
#include "vec3.h"

extern char **environ;

#define RENDER_TUBE_SIDES 12       /* segments around a muscle tube / axis / arrow shaft */
#define RENDER_SPHERE_STACKS 8     /* latitude bands of a joint sphere */
#define RENDER_MUSCLE_RADIUS 0.004 /* [m] tube radius at zero tension (or always) */
#define RENDER_LOAD_M_PER_N 0.01   /* [m/N] arrow length per newton */
#define RENDER_LOAD_MAX_LEN 0.25   /* [m] longest arrow */
#define RENDER_TARGET_DROP 0.05    /* [m] without meshes, named views look this far below the trochlea */
#define RENDER_MAX_POLYLINE 256    /* points of one drawn muscle path */

/* LeakSanitizer hook (ASan builds, .ci/run uses detect_leaks=1): OSMesa in Mesa 22 never
 * frees the framebuffer it makes in OSMesaMakeCurrent and a few driver objects; those are
 * Mesa's, not ours, so they are suppressed for every program that links the renderer. */
const char *__lsan_default_suppressions(void);
/* visible despite -fvisibility=hidden (CMakeLists.txt): the sanitizer runtime looks it up */
__attribute__((visibility("default"))) const char *__lsan_default_suppressions(void) {
    return "leak:libOSMesa.so\n";
}

struct Renderer {
    OSMesaContext ctx;
    unsigned char *pixels;               /* [width*height*4] RGBA colour buffer, top row first */
    int width, height;
    RenderDef def;                       /* copied at create */
    const ElbowModel *model;             /* borrowed: the model the lists were built from */
    GLuint body_list[ELBOW_MAX_BODIES];  /* display list per body mesh, 0 = no mesh */
    GLuint tube_list;                    /* unit open cylinder: radius 1, z in [0, 1] */
    GLuint sphere_list;                  /* unit sphere */
    GLuint cone_list;                    /* unit cone: base radius 1 at z = 0, apex at z = 1, closed */
    double view[16], proj[16];           /* column-major camera of the last frame */
    double center[3];                    /* [m] world: named views aim here (arm_bounds centre) */
    double grid_y;                       /* [m] world height of the ground grid */
};

/* ------------------------------------------------------------------ bitmap font --- */

/* 5x7 glyphs on a 5x9 cell (rows top to bottom, the last two are descenders, NULL = blank),
 * '#' = ink. Upper case is drawn as lower case; characters not listed are blank. */
#define FONT_ROWS 9
typedef struct {
    char c;
    const char *rows[FONT_ROWS];
} Glyph;

static const Glyph FONT[] = {
    {'0', {".###.", "#...#", "#..##", "#.#.#", "##..#", "#...#", ".###."}},
    {'1', {"..#..", ".##..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'2', {".###.", "#...#", "....#", "...#.", "..#..", ".#...", "#####"}},
    {'3', {"#####", "...#.", "..#..", "...#.", "....#", "#...#", ".###."}},
    {'4', {"...#.", "..##.", ".#.#.", "#..#.", "#####", "...#.", "...#."}},
    {'5', {"#####", "#....", "####.", "....#", "....#", "#...#", ".###."}},
    {'6', {"..##.", ".#...", "#....", "####.", "#...#", "#...#", ".###."}},
    {'7', {"#####", "....#", "...#.", "..#..", ".#...", ".#...", ".#..."}},
    {'8', {".###.", "#...#", "#...#", ".###.", "#...#", "#...#", ".###."}},
    {'9', {".###.", "#...#", "#...#", ".####", "....#", "...#.", ".##.."}},
    {'.', {".....", ".....", ".....", ".....", ".....", ".##..", ".##.."}},
    {',', {".....", ".....", ".....", ".....", ".##..", "..#..", ".#..."}},
    {'-', {".....", ".....", ".....", "#####", ".....", ".....", "....."}},
    {'+', {".....", "..#..", "..#..", "#####", "..#..", "..#..", "....."}},
    {'=', {".....", ".....", "#####", ".....", "#####", ".....", "....."}},
    {':', {".....", ".##..", ".##..", ".....", ".##..", ".##..", "....."}},
    {'/', {".....", "....#", "...#.", "..#..", ".#...", "#....", "....."}},
    {'(', {"...#.", "..#..", ".#...", ".#...", ".#...", "..#..", "...#."}},
    {')', {".#...", "..#..", "...#.", "...#.", "...#.", "..#..", ".#..."}},
    {'%', {"##...", "##..#", "...#.", "..#..", ".#...", "#..##", "...##"}},
    {'a', {".....", ".....", ".###.", "....#", ".####", "#...#", ".####"}},
    {'b', {"#....", "#....", "#.##.", "##..#", "#...#", "#...#", "####."}},
    {'c', {".....", ".....", ".###.", "#....", "#....", "#...#", ".###."}},
    {'d', {"....#", "....#", ".##.#", "#..##", "#...#", "#...#", ".####"}},
    {'e', {".....", ".....", ".###.", "#...#", "#####", "#....", ".###."}},
    {'f', {"..##.", ".#..#", ".#...", "###..", ".#...", ".#...", ".#..."}},
    {'g', {".....", ".....", ".####", "#...#", "#...#", "#...#", ".####", "....#", ".###."}},
    {'h', {"#....", "#....", "#.##.", "##..#", "#...#", "#...#", "#...#"}},
    {'i', {"..#..", ".....", ".##..", "..#..", "..#..", "..#..", ".###."}},
    {'j', {"...#.", ".....", "..##.", "...#.", "...#.", "...#.", "...#.", "#..#.", ".##.."}},
    {'k', {"#....", "#....", "#..#.", "#.#..", "##...", "#.#..", "#..#."}},
    {'l', {".##..", "..#..", "..#..", "..#..", "..#..", "..#..", ".###."}},
    {'m', {".....", ".....", "##.#.", "#.#.#", "#.#.#", "#...#", "#...#"}},
    {'n', {".....", ".....", "#.##.", "##..#", "#...#", "#...#", "#...#"}},
    {'o', {".....", ".....", ".###.", "#...#", "#...#", "#...#", ".###."}},
    {'p', {".....", ".....", "####.", "#...#", "#...#", "#...#", "####.", "#....", "#...."}},
    {'q', {".....", ".....", ".####", "#...#", "#...#", "#...#", ".####", "....#", "....#"}},
    {'r', {".....", ".....", "#.##.", "##..#", "#....", "#....", "#...."}},
    {'s', {".....", ".....", ".###.", "#....", ".###.", "....#", "####."}},
    {'t', {".#...", ".#...", "###..", ".#...", ".#...", ".#..#", "..##."}},
    {'u', {".....", ".....", "#...#", "#...#", "#...#", "#..##", ".##.#"}},
    {'v', {".....", ".....", "#...#", "#...#", "#...#", ".#.#.", "..#.."}},
    {'w', {".....", ".....", "#...#", "#...#", "#.#.#", "#.#.#", ".#.#."}},
    {'x', {".....", ".....", "#...#", ".#.#.", "..#..", ".#.#.", "#...#"}},
    {'y', {".....", ".....", "#...#", "#...#", "#...#", "#...#", ".####", "....#", ".###."}},
    {'z', {".....", ".....", "#####", "...#.", "..#..", ".#...", "#####"}},
};

/* the glyph of a character, NULL = blank */
static const Glyph *font_glyph(char c) {
    if (c >= 'A' && c <= 'Z') c = (char)(c - 'A' + 'a');
    for (size_t i = 0; i < sizeof FONT / sizeof FONT[0]; i++)
        if (FONT[i].c == c) return &FONT[i];
    return NULL;
}

/* 1 if cell (row r, column c) of a glyph is inked; outside the cell is blank */
static int glyph_ink(const Glyph *g, int r, int c) {
    return g && r >= 0 && r < FONT_ROWS && c >= 0 && c < 5 && g->rows[r] && g->rows[r][c] == '#';
}

/* writes text into the RGBA buffer (top row first) at (x0, y0) with integer pixel scale: a
 * one-cell halo in the halo colour first (readable over bones and muscles), then the ink;
 * clipped to the frame */
static void draw_text(unsigned char *px, int w, int h, int x0, int y0, int scale, const char *text,
                      const unsigned char ink[3], const unsigned char halo[3]) {
    for (int pass = 0; pass < 2; pass++)
        for (int k = 0; text[k]; k++) {
            const Glyph *g = font_glyph(text[k]);
            if (!g) continue;
            int gx = x0 + k * 6 * scale;
            for (int r = -1; r <= FONT_ROWS; r++)
                for (int c = -1; c <= 5; c++) {
                    int on = glyph_ink(g, r, c);
                    if (pass == 0 && !on)
                        for (int dr = -1; dr <= 1 && !on; dr++)
                            for (int dc = -1; dc <= 1 && !on; dc++) on = glyph_ink(g, r + dr, c + dc);
                    if (!on) continue;
                    const unsigned char *col = pass == 0 ? halo : ink;
                    for (int dy = 0; dy < scale; dy++)
                        for (int dx = 0; dx < scale; dx++) {
                            int x = gx + c * scale + dx, y = y0 + r * scale + dy;
                            if (x < 0 || y < 0 || x >= w || y >= h) continue;
                            unsigned char *p = px + ((size_t)y * (size_t)w + (size_t)x) * 4;
                            p[0] = col[0];
                            p[1] = col[1];
                            p[2] = col[2];
                            p[3] = 255;
                        }
                }
        }
}

/* ---------------------------------------------------------------- validation --- */

/* 1 if all three components are finite */
static int finite3(const double v[3]) { return isfinite(v[0]) && isfinite(v[1]) && isfinite(v[2]); }

/* the scene schema's render section (scene_schema.c) and the camera rule: the checks a scene
 * file's render keys get from the reader, for a RenderDef that may have been built in code */
int render_check_def(const RenderDef *r, ElbowError *err) {
    if (schema_check_struct(&scene_render_schema, r, "render", err)) return err->code;
    const char *key;
    const char *why = r->view == VIEW_CUSTOM ? model_camera_problem(r, &key) : NULL;
    if (why) return elbow_fail(err, ELBOW_EXIT_SCENE, "render.camera.%s: %s", key, why);
    return 0;
}

/* -------------------------------------------------------------------- camera --- */

/* column-major 4x4 helpers; M[col*4 + row] */
static void m4_identity(double M[16]) {
    for (int k = 0; k < 16; k++) M[k] = (k % 5 == 0) ? 1.0 : 0.0;
}

/* the view matrix of gluLookAt */
static void m4_look_at(double M[16], const double eye[3], const double target[3], const double up[3]) {
    double f[3], s[3], u[3];
    v3_sub(f, target, eye);
    v3_normalize(f);
    v3_cross(s, f, up);
    v3_normalize(s);
    v3_cross(u, s, f);
    m4_identity(M);
    M[0] = s[0]; M[4] = s[1]; M[8] = s[2];
    M[1] = u[0]; M[5] = u[1]; M[9] = u[2];
    M[2] = -f[0]; M[6] = -f[1]; M[10] = -f[2];
    M[12] = -v3_dot(s, eye);
    M[13] = -v3_dot(u, eye);
    M[14] = v3_dot(f, eye);
}

/* the projection matrix of glFrustum, symmetric, vertical fov */
static void m4_perspective(double M[16], double fov_deg, double aspect, double n, double f) {
    double top = n * tan(DEG2RAD(fov_deg) * 0.5), right = top * aspect;
    for (int k = 0; k < 16; k++) M[k] = 0.0;
    M[0] = n / right;
    M[5] = n / top;
    M[10] = -(f + n) / (f - n);
    M[11] = -1.0;
    M[14] = -2.0 * f * n / (f - n);
}

/* pose (R row-major, t) -> column-major 4x4 */
static void m4_from_pose(double M[16], const double R[9], const double t[3]) {
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) M[j * 4 + i] = R[3 * i + j];
    M[3] = M[7] = M[11] = 0.0;
    M[12] = t[0]; M[13] = t[1]; M[14] = t[2]; M[15] = 1.0;
}

/* world point of a reference-frame point on the humerus at its model placement */
static void humerus_placed(const ElbowModel *m, const double p[3], double out[3]) {
    m3_mulv(out, m->elbow.humerus_rotation, p);
    v3_add(out, out, m->elbow.humerus_translation);
}

/* grows the box [lo, hi] to contain x */
static void box_add(double lo[3], double hi[3], const double x[3]) {
    for (int k = 0; k < 3; k++) {
        lo[k] = fmin(lo[k], x[k]);
        hi[k] = fmax(hi[k], x[k]);
    }
}

/* World bounding box of the arm over its range of motion: the mesh vertices (about 2000 per
 * body at most) at 9 flexion angles from flexion_min to flexion_max and pronation_min, 0 and
 * pronation_max, placed by the arm's kinematics (kinematics.h, as sim_set_coordinates places them).
 * follow_half (may be NULL) gets the largest |x - c| per world axis over those poses, with c
 * the pose's trochlea-DRUJ midpoint (the follow view's target). Without meshes the box is the
 * single point 5 cm below the trochlea. Returns 1 if a mesh contributed. */
static int arm_bounds(const ElbowModel *m, double lo[3], double hi[3], double follow_half[3]) {
    const ElbowDef *d = &m->elbow;
    int any = 0;
    double fh[3] = {0, 0, 0};
    v3_set(lo, INFINITY, INFINITY, INFINITY);
    v3_set(hi, -INFINITY, -INFINITY, -INFINITY);
    for (int fi = 0; fi < 9; fi++) {
        double flex = d->flexion_min + (d->flexion_max - d->flexion_min) * fi / 8.0;
        for (int pi = 0; pi < 3; pi++) {
            double pro = pi == 0 ? d->pronation_min : pi == 1 ? 0.0 : d->pronation_max;
            ArmPose P;
            kinematics_pose(m, flex, pro, 0.0, 0.0, &P);
            /* the follow view's target: trochlea-DRUJ midpoint (the ulna's DRUJ) */
            double uw[3], c[3];
            m3_mulv(uw, P.R[d->ulna], d->druj);
            v3_add(uw, uw, P.t[d->ulna]);
            v3_add(c, P.trochlea, uw);
            v3_scale(c, c, 0.5);
            for (int i = 0; i < m->nbodies; i++) {
                const Mesh *me = &m->meshes[i];
                if (me->nvertices <= 0 || !me->vertices) continue;
                int stride = me->nvertices / 2000 + 1;
                for (int v = 0; v < me->nvertices; v += stride) {
                    double w[3];
                    m3_mulv(w, P.R[i], me->vertices + 3 * v);
                    v3_add(w, w, P.t[i]);
                    box_add(lo, hi, w);
                    for (int k = 0; k < 3; k++) fh[k] = fmax(fh[k], fabs(w[k] - c[k]));
                }
                any = 1;
            }
        }
    }
    if (!any) {
        double c[3];
        humerus_placed(m, d->trochlea, c);
        c[1] -= RENDER_TARGET_DROP;
        v3_copy(lo, c);
        v3_copy(hi, c);
    }
    if (follow_half) v3_copy(follow_half, fh);
    return any;
}

/* screen axes of a named view: world axis index shown left-right, bottom-top, along the view */
static void view_axes(CameraView v, int *sx, int *sy, int *sz) {
    switch (v) {
    case VIEW_FRONT: *sx = 2; *sy = 1; *sz = 0; break; /* from +x: right = -z */
    case VIEW_TOP: *sx = 2; *sy = 0; *sz = 1; break;   /* from +y, up +x: right = +z */
    default: *sx = 0; *sy = 1; *sz = 2; break;         /* from +z: right = +x */
    }
}

double render_fit_distance(const ElbowModel *m, const RenderDef *r) {
    double lo[3], hi[3], fh[3];
    arm_bounds(m, lo, hi, fh);
    int sx, sy, sz;
    view_axes(r->view, &sx, &sy, &sz);
    double fov = (r->fov_deg > 1.0 && r->fov_deg < 170.0) ? r->fov_deg : 35.0;
    double aspect = (r->width > 0 && r->height > 0) ? (double)r->width / r->height : 4.0 / 3.0;
    double tv = tan(DEG2RAD(fov) * 0.5);
    double hx = 0.5 * (hi[sx] - lo[sx]), hy = 0.5 * (hi[sy] - lo[sy]), hz = 0.5 * (hi[sz] - lo[sz]);
    if (r->view == VIEW_FOLLOW) { /* the target moves with the forearm */
        hx = fh[sx];
        hy = fh[sy];
        hz = fh[sz];
    }
    /* the near face of the box is hz closer to the eye than the target */
    double d = 1.05 * fmax(hy / tv, hx / (tv * aspect)) + hz;
    return d > 0.05 ? d : 0.05;
}

/* camera matrices: named views aim at the arm's centre (rd->center), follow at the midpoint
 * of the trochlea and DRUJ world positions, custom at the def's target */
static void camera_set(Renderer *rd, const double troch[3], const double druj[3]) {
    const RenderDef *r = &rd->def;
    double eye[3], target[3], up[3] = {0, 1, 0};
    v3_copy(target, rd->center);
    switch (r->view) {
    case VIEW_FRONT:
        v3_set(eye, target[0] + r->distance, target[1], target[2]);
        break;
    case VIEW_TOP:
        v3_set(eye, target[0], target[1] + r->distance, target[2]);
        v3_set(up, 1, 0, 0);
        break;
    case VIEW_FOLLOW:
        v3_add(target, troch, druj);
        v3_scale(target, target, 0.5);
        v3_set(eye, target[0], target[1], target[2] + r->distance);
        break;
    case VIEW_CUSTOM:
        v3_copy(eye, r->eye);
        v3_copy(target, r->target);
        v3_copy(up, r->up);
        break;
    case VIEW_SIDE:
    default:
        v3_set(eye, target[0], target[1], target[2] + r->distance);
        break;
    }
    double dist = v3_dist(eye, target);
    double n = fmax(0.002, 0.02 * dist), f = 4.0 * dist + 3.0;
    m4_look_at(rd->view, eye, target, up);
    m4_perspective(rd->proj, r->fov_deg, (double)rd->width / (double)rd->height, n, f);
}

void render_view_target(const Renderer *rd, double target[3]) { v3_copy(target, rd->center); }

int render_project(const Renderer *rd, const double world[3], double *px, double *py) {
    double e[4], c[4];
    for (int i = 0; i < 4; i++)
        e[i] = rd->view[i] * world[0] + rd->view[4 + i] * world[1] + rd->view[8 + i] * world[2] + rd->view[12 + i];
    for (int i = 0; i < 4; i++)
        c[i] = rd->proj[i] * e[0] + rd->proj[4 + i] * e[1] + rd->proj[8 + i] * e[2] + rd->proj[12 + i] * e[3];
    if (!(c[3] > 1e-12)) return 0;
    *px = (c[0] / c[3] + 1.0) * 0.5 * rd->width;
    *py = (1.0 - c[1] / c[3]) * 0.5 * rd->height;
    return 1;
}

/* ------------------------------------------------------------ static geometry --- */

/* display list of a mesh with its smooth vertex normals (flat ones if it has none) */
static GLuint compile_mesh(const Mesh *me) {
    GLuint l = glGenLists(1);
    if (!l) return 0;
    glNewList(l, GL_COMPILE);
    glBegin(GL_TRIANGLES);
    for (int t = 0; t < me->ntriangles; t++) {
        const uint32_t *ix = me->indices + 3 * t;
        if (!me->normals) { /* flat normal */
            double a[3], b[3], n[3];
            v3_sub(a, me->vertices + 3 * ix[1], me->vertices + 3 * ix[0]);
            v3_sub(b, me->vertices + 3 * ix[2], me->vertices + 3 * ix[0]);
            v3_cross(n, a, b);
            v3_normalize(n);
            glNormal3dv(n);
        }
        for (int k = 0; k < 3; k++) {
            if (me->normals) glNormal3dv(me->normals + 3 * ix[k]);
            glVertex3dv(me->vertices + 3 * ix[k]);
        }
    }
    glEnd();
    glEndList();
    return l;
}

/* display list of the unit open cylinder: radius 1 about z, z in [0, 1] */
static GLuint compile_tube(void) {
    GLuint l = glGenLists(1);
    glNewList(l, GL_COMPILE);
    glBegin(GL_QUAD_STRIP);
    for (int i = 0; i <= RENDER_TUBE_SIDES; i++) {
        double a = 2.0 * ELBOW_PI * (double)(i % RENDER_TUBE_SIDES) / RENDER_TUBE_SIDES;
        double c = cos(a), s = sin(a);
        glNormal3d(c, s, 0.0);
        glVertex3d(c, s, 1.0);
        glVertex3d(c, s, 0.0);
    }
    glEnd();
    glEndList();
    return l;
}

/* display list of the unit sphere */
static GLuint compile_sphere(void) {
    GLuint l = glGenLists(1);
    glNewList(l, GL_COMPILE);
    for (int j = 0; j < RENDER_SPHERE_STACKS; j++) {
        double t0 = ELBOW_PI * (double)j / RENDER_SPHERE_STACKS - 0.5 * ELBOW_PI;
        double t1 = ELBOW_PI * (double)(j + 1) / RENDER_SPHERE_STACKS - 0.5 * ELBOW_PI;
        glBegin(GL_QUAD_STRIP);
        for (int i = 0; i <= RENDER_TUBE_SIDES; i++) {
            double a = 2.0 * ELBOW_PI * (double)(i % RENDER_TUBE_SIDES) / RENDER_TUBE_SIDES;
            double p1[3] = {cos(t1) * cos(a), cos(t1) * sin(a), sin(t1)};
            double p0[3] = {cos(t0) * cos(a), cos(t0) * sin(a), sin(t0)};
            glNormal3dv(p1);
            glVertex3dv(p1);
            glNormal3dv(p0);
            glVertex3dv(p0);
        }
        glEnd();
    }
    glEndList();
    return l;
}

/* display list of the unit cone: base radius 1 at z = 0 (closed), apex at z = 1 */
static GLuint compile_cone(void) {
    GLuint l = glGenLists(1);
    const double k = 1.0 / sqrt(2.0);
    glNewList(l, GL_COMPILE);
    glBegin(GL_TRIANGLES);
    for (int i = 0; i < RENDER_TUBE_SIDES; i++) {
        double a0 = 2.0 * ELBOW_PI * (double)i / RENDER_TUBE_SIDES;
        double a1 = 2.0 * ELBOW_PI * (double)((i + 1) % RENDER_TUBE_SIDES) / RENDER_TUBE_SIDES;
        double am = 0.5 * (a0 + 2.0 * ELBOW_PI * (double)(i + 1) / RENDER_TUBE_SIDES);
        /* side */
        glNormal3d(cos(a0) * k, sin(a0) * k, k);
        glVertex3d(cos(a0), sin(a0), 0.0);
        glNormal3d(cos(a1) * k, sin(a1) * k, k);
        glVertex3d(cos(a1), sin(a1), 0.0);
        glNormal3d(cos(am) * k, sin(am) * k, k);
        glVertex3d(0.0, 0.0, 1.0);
        /* base */
        glNormal3d(0.0, 0.0, -1.0);
        glVertex3d(0.0, 0.0, 0.0);
        glVertex3d(cos(a1), sin(a1), 0.0);
        glVertex3d(cos(a0), sin(a0), 0.0);
    }
    glEnd();
    glEndList();
    return l;
}

/* -------------------------------------------------------------- create/destroy --- */

/* deletes the display lists and the context */
static void release_gl(Renderer *rd) {
    if (!rd->ctx) return;
    if (OSMesaMakeCurrent(rd->ctx, rd->pixels, GL_UNSIGNED_BYTE, rd->width, rd->height)) {
        for (int i = 0; i < ELBOW_MAX_BODIES; i++)
            if (rd->body_list[i]) glDeleteLists(rd->body_list[i], 1);
        if (rd->tube_list) glDeleteLists(rd->tube_list, 1);
        if (rd->sphere_list) glDeleteLists(rd->sphere_list, 1);
        if (rd->cone_list) glDeleteLists(rd->cone_list, 1);
        OSMesaMakeCurrent(NULL, NULL, 0, 0, 0);
    }
    OSMesaDestroyContext(rd->ctx);
    rd->ctx = NULL;
}

void render_destroy(Renderer *rd) {
    if (!rd) return;
    release_gl(rd);
    free(rd->pixels);
    free(rd);
}

/* makes the renderer's context current and the buffer top row first */
static int make_current(Renderer *rd, ElbowError *err) {
    if (!OSMesaMakeCurrent(rd->ctx, rd->pixels, GL_UNSIGNED_BYTE, rd->width, rd->height))
        return elbow_fail(err, ELBOW_EXIT_RENDER, "render: OSMesaMakeCurrent failed for a %dx%d frame",
                          rd->width, rd->height);
    OSMesaPixelStore(OSMESA_Y_UP, 0);
    return 0;
}

Renderer *render_create(const ElbowModel *m, const RenderDef *r, ElbowError *err) {
    if (render_check_def(r, err)) return NULL;
    Renderer *rd = calloc(1, sizeof *rd);
    if (!rd) {
        elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
        return NULL;
    }
    rd->def = *r;
    if (r->view != VIEW_CUSTOM && r->distance == 0.0) rd->def.distance = render_fit_distance(m, r);
    rd->model = m;
    rd->width = r->width;
    rd->height = r->height;
    rd->pixels = calloc((size_t)r->width * (size_t)r->height, 4);
    if (!rd->pixels) {
        elbow_fail(err, ELBOW_EXIT_RENDER, "render: out of memory for a %dx%d frame", r->width, r->height);
        render_destroy(rd);
        return NULL;
    }
    rd->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, NULL);
    if (!rd->ctx) {
        elbow_fail(err, ELBOW_EXIT_RENDER,
                   "render: cannot create an OSMesa context (RGBA, 24-bit depth); is libOSMesa "
                   "(libosmesa6) installed and working?");
        render_destroy(rd);
        return NULL;
    }
    if (make_current(rd, err)) {
        render_destroy(rd);
        return NULL;
    }
    const GLubyte *renderer = glGetString(GL_RENDERER);
    if (!renderer) {
        elbow_fail(err, ELBOW_EXIT_RENDER,
                   "render: glGetString(GL_RENDERER) is NULL: GL calls are not reaching OSMesa "
                   "(was libGL or libOpenGL linked before libOSMesa? link only OSMesa)");
        render_destroy(rd);
        return NULL;
    }
    /* static geometry */
    for (int i = 0; i < m->nbodies; i++)
        if (m->meshes[i].ntriangles > 0) rd->body_list[i] = compile_mesh(&m->meshes[i]);
    rd->tube_list = compile_tube();
    rd->sphere_list = compile_sphere();
    rd->cone_list = compile_cone();
    GLenum ge = glGetError();
    if (ge != GL_NO_ERROR) {
        elbow_fail(err, ELBOW_EXIT_RENDER, "render: GL error 0x%04x while compiling the meshes", (unsigned)ge);
        render_destroy(rd);
        return NULL;
    }
    /* named views aim at the centre of the arm's range of motion; the ground grid lies 2 cm
     * below its lowest point (45 cm below the trochlea without meshes) */
    double lo[3], hi[3], troch[3], druj[3];
    int meshed = arm_bounds(m, lo, hi, NULL);
    v3_add(rd->center, lo, hi);
    v3_scale(rd->center, rd->center, 0.5);
    humerus_placed(m, m->elbow.trochlea, troch);
    humerus_placed(m, m->elbow.druj, druj);
    rd->grid_y = meshed ? lo[1] - 0.02 : troch[1] - 0.45;
    camera_set(rd, troch, druj);
    return rd;
}

const unsigned char *render_pixels(const Renderer *rd) { return rd->pixels; }
int render_width(const Renderer *rd) { return rd->width; }
int render_height(const Renderer *rd) { return rd->height; }

/* ---------------------------------------------------------------------- draw --- */

/* a unit vector perpendicular to unit w, from the world axis least aligned with it */
static void perpendicular(const double w[3], double u[3]) {
    double ax[3] = {0, 0, 0};
    int k = fabs(w[0]) < fabs(w[1]) ? (fabs(w[0]) < fabs(w[2]) ? 0 : 2) : (fabs(w[1]) < fabs(w[2]) ? 1 : 2);
    ax[k] = 1.0;
    v3_cross(u, w, ax);
    v3_normalize(u);
}

/* a lit unit shape placed with axis a -> b and radius r (tube, cone) */
static void draw_along(GLuint list, const double a[3], const double b[3], double r) {
    double d[3], w[3], u[3], v[3], M[16];
    v3_sub(d, b, a);
    double len = v3_norm(d);
    if (!(len > 1e-9)) return;
    v3_scale(w, d, 1.0 / len);
    perpendicular(w, u);
    v3_cross(v, w, u);
    for (int i = 0; i < 3; i++) {
        M[i] = u[i] * r;
        M[4 + i] = v[i] * r;
        M[8 + i] = d[i];
        M[12 + i] = a[i];
    }
    M[3] = M[7] = M[11] = 0.0;
    M[15] = 1.0;
    glPushMatrix();
    glMultMatrixd(M);
    glCallList(list);
    glPopMatrix();
}

/* a lit sphere of radius r at c */
static void draw_sphere(const Renderer *rd, const double c[3], double r) {
    glPushMatrix();
    glTranslated(c[0], c[1], c[2]);
    glScaled(r, r, r);
    glCallList(rd->sphere_list);
    glPopMatrix();
}

/* the drawn path of muscle i: its active points with each wrap arc sampled (path.h) */
static int muscle_polyline(const SimState *s, int i, double (*out)[3], int max) {
    return path_polyline(s, i, out, max);
}

/* relaxed blue -> active red, like OpenSim's activation colouring */
static void activation_color(double a, double c[3]) {
    static const double relaxed[3] = {0.10, 0.22, 0.85}, active[3] = {0.88, 0.08, 0.06};
    if (!(a > 0.0)) a = 0.0; /* NaN too */
    if (a > 1.0) a = 1.0;
    for (int k = 0; k < 3; k++) c[k] = relaxed[k] + a * (active[k] - relaxed[k]);
}

/* the tension [N] that draws the full muscle_width_by_force radius (100 N if unknown) */
static double muscle_max_force(const MuscleDef *md) {
    double f = muscle_law_class(md->law)->max_force(model_law_params(md, md->law));
    return (isfinite(f) && f > 0.0) ? f : 100.0;
}

/* Emits (inside glBegin(GL_TRIANGLES)) a closed tube of radius r along the polyline p[0..n-1]:
 * one ring of RENDER_TUBE_SIDES vertices per point, in the plane bisecting the two segments
 * (stretched there so the tube keeps its radius through the bend), ring frames carried along
 * by parallel transport so the tube does not twist, flat end caps. Counter-clockwise seen
 * from outside. Consecutive points closer than 1e-6 m are merged. */
static void emit_tube(const double (*p)[3], int n, double r) {
    double q[RENDER_MAX_POLYLINE][3];
    int m = 0;
    for (int k = 0; k < n && m < RENDER_MAX_POLYLINE; k++)
        if (m == 0 || v3_dist(p[k], q[m - 1]) > 1e-6) v3_copy(q[m++], p[k]);
    if (m < 2) return;
    double ring[2][RENDER_TUBE_SIDES][3], nrm[2][RENDER_TUBE_SIDES][3], u[3], t[3], t0[3];
    for (int k = 0; k < m; k++) {
        double din[3] = {0, 0, 0}, dout[3] = {0, 0, 0}, v[3];
        if (k > 0) { v3_sub(din, q[k], q[k - 1]); v3_normalize(din); }
        if (k + 1 < m) { v3_sub(dout, q[k + 1], q[k]); v3_normalize(dout); }
        const double *dseg = k + 1 < m ? dout : din;
        v3_add(t, din, dout);
        if (v3_normalize(t) < 1e-6) v3_copy(t, dseg); /* a reversal: ring across the next segment */
        if (k == 0) {
            perpendicular(t, u);
            v3_copy(t0, t);
        } else {
            v3_madd(u, u, t, -v3_dot(u, t));
            if (v3_normalize(u) < 1e-6) perpendicular(t, u);
        }
        v3_cross(v, t, u);
        int cur = k & 1;
        for (int j = 0; j < RENDER_TUBE_SIDES; j++) {
            double a = 2.0 * ELBOW_PI * j / RENDER_TUBE_SIDES, o[3];
            v3_scale(o, u, cos(a));
            v3_madd(o, o, v, sin(a));
            double od = v3_dot(o, dseg);
            double sc = r / sqrt(fmax(0.25, 1.0 - od * od));
            v3_madd(ring[cur][j], q[k], o, sc);
            v3_copy(nrm[cur][j], o);
        }
        if (k == 0) { /* start cap, facing back along the tube */
            glNormal3d(-t0[0], -t0[1], -t0[2]);
            for (int j = 0; j < RENDER_TUBE_SIDES; j++) {
                glVertex3dv(q[0]);
                glVertex3dv(ring[0][(j + 1) % RENDER_TUBE_SIDES]);
                glVertex3dv(ring[0][j]);
            }
            continue;
        }
        int prev = cur ^ 1;
        for (int j = 0; j < RENDER_TUBE_SIDES; j++) {
            int j1 = (j + 1) % RENDER_TUBE_SIDES;
            glNormal3dv(nrm[prev][j]);  glVertex3dv(ring[prev][j]);
            glNormal3dv(nrm[prev][j1]); glVertex3dv(ring[prev][j1]);
            glNormal3dv(nrm[cur][j1]);  glVertex3dv(ring[cur][j1]);
            glNormal3dv(nrm[prev][j]);  glVertex3dv(ring[prev][j]);
            glNormal3dv(nrm[cur][j1]);  glVertex3dv(ring[cur][j1]);
            glNormal3dv(nrm[cur][j]);   glVertex3dv(ring[cur][j]);
        }
        if (k == m - 1) { /* end cap */
            glNormal3dv(t);
            for (int j = 0; j < RENDER_TUBE_SIDES; j++) {
                glVertex3dv(q[k]);
                glVertex3dv(ring[cur][j]);
                glVertex3dv(ring[cur][(j + 1) % RENDER_TUBE_SIDES]);
            }
        }
    }
}

/* every muscle as a tube along its path, coloured by activation */
static void draw_muscles(const Renderer *rd, const ElbowModel *m, const SimState *s) {
    double pts[RENDER_MAX_POLYLINE][3], col[3];
    glBegin(GL_TRIANGLES);
    for (int i = 0; i < m->nmuscles; i++) {
        const MuscleState *ms = &s->muscle[i];
        int n = muscle_polyline(s, i, pts, RENDER_MAX_POLYLINE), finite = n >= 2;
        for (int k = 0; k < n && finite; k++) finite = finite3(pts[k]);
        if (!finite) continue;
        double r = RENDER_MUSCLE_RADIUS;
        if (rd->def.muscle_width_by_force) {
            double f = ms->tension / muscle_max_force(&m->muscles[i]);
            if (!(f > 0.0)) f = 0.0;
            if (f > 1.5) f = 1.5;
            r *= 0.5 + 1.5 * sqrt(f); /* 2 mm slack, 8 mm at max force, 9.3 mm at most */
        }
        activation_color(ms->activation, col);
        glColor3dv(col);
        emit_tube((const double (*)[3])pts, n, r);
    }
    glEnd();
}

/* each external load as an arrow from its point along its force, 1 cm/N up to 25 cm */
static void draw_loads(const Renderer *rd, const ElbowModel *m, const SimState *s) {
    glColor3d(0.10, 0.62, 0.18);
    for (int k = 0; k < m->nloads; k++) {
        const double *f = s->load_force[k];
        double mag = v3_norm(f), p[3], dir[3], q[3], tip[3];
        if (!(mag > 1e-9) || !isfinite(mag)) continue;
        sim_point_world(s, m->loads[k].body, m->loads[k].point, p);
        double len = fmin(RENDER_LOAD_M_PER_N * mag, RENDER_LOAD_MAX_LEN);
        double head = fmin(0.35 * len, 0.03);
        v3_scale(dir, f, 1.0 / mag);
        v3_madd(q, p, dir, len - head);
        v3_madd(tip, p, dir, len);
        draw_along(rd->tube_list, p, q, 0.0025);
        draw_along(rd->cone_list, q, tip, fmax(0.006, 0.3 * head));
    }
}

/* the flexion and pronation axes in the current pose */
static void draw_axes(const Renderer *rd, const ElbowModel *m, const SimState *s) {
    const ElbowDef *d = &m->elbow;
    double c[3], ax[3], a[3], b[3];
    /* flexion axis through the trochlea, fixed on the humerus */
    sim_point_world(s, d->humerus, d->trochlea, c);
    sim_flexion_axis_world(s, ax);
    v3_madd(a, c, ax, -0.07);
    v3_madd(b, c, ax, 0.07);
    glColor3d(1.0, 0.55, 0.0);
    draw_along(rd->tube_list, a, b, 0.002);
    draw_sphere(rd, a, 0.002);
    draw_sphere(rd, b, 0.002);
    /* pronation axis capitulum -> DRUJ, fixed on the ulna, 2 cm beyond both ends */
    sim_point_world(s, d->ulna, d->capitulum, a);
    sim_point_world(s, d->ulna, d->druj, b);
    v3_sub(ax, a, b);
    v3_normalize(ax);
    v3_madd(a, a, ax, 0.02);
    v3_madd(b, b, ax, -0.02);
    glColor3d(0.60, 0.20, 0.80);
    draw_along(rd->tube_list, a, b, 0.002);
    draw_sphere(rd, a, 0.002);
    draw_sphere(rd, b, 0.002);
}

/* a 1.2 m ground grid of 10 cm squares under the arm, a shade off the background */
static void draw_grid(const Renderer *rd, const double center[3]) {
    const double *bg = rd->def.background;
    double lum = 0.3 * bg[0] + 0.59 * bg[1] + 0.11 * bg[2];
    double g = lum > 0.5 ? lum - 0.25 : lum + 0.25;
    double cx = 0.1 * floor(center[0] / 0.1 + 0.5), cz = 0.1 * floor(center[2] / 0.1 + 0.5);
    glDisable(GL_LIGHTING);
    glColor3d(g, g, g);
    glBegin(GL_LINES);
    for (int i = -6; i <= 6; i++) {
        glVertex3d(cx + 0.1 * i, rd->grid_y, cz - 0.6);
        glVertex3d(cx + 0.1 * i, rd->grid_y, cz + 0.6);
        glVertex3d(cx - 0.6, rd->grid_y, cz + 0.1 * i);
        glVertex3d(cx + 0.6, rd->grid_y, cz + 0.1 * i);
    }
    glEnd();
    glEnable(GL_LIGHTING);
}

/* lights fixed to the camera: a key light from the upper left, a weak fill from the lower right */
static void setup_lights(void) {
    static const GLfloat key_pos[4] = {-0.45f, 0.65f, 0.62f, 0.0f};
    static const GLfloat key_diffuse[4] = {0.68f, 0.68f, 0.68f, 1.0f};
    static const GLfloat key_specular[4] = {0.22f, 0.22f, 0.22f, 1.0f};
    static const GLfloat fill_pos[4] = {0.6f, -0.35f, 0.5f, 0.0f};
    static const GLfloat fill_diffuse[4] = {0.22f, 0.22f, 0.22f, 1.0f};
    static const GLfloat none[4] = {0.0f, 0.0f, 0.0f, 1.0f};
    static const GLfloat ambient[4] = {0.24f, 0.24f, 0.24f, 1.0f};
    static const GLfloat mat_specular[4] = {0.35f, 0.35f, 0.35f, 1.0f};
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, ambient);
    glLightfv(GL_LIGHT0, GL_POSITION, key_pos);
    glLightfv(GL_LIGHT0, GL_DIFFUSE, key_diffuse);
    glLightfv(GL_LIGHT0, GL_SPECULAR, key_specular);
    glLightfv(GL_LIGHT0, GL_AMBIENT, none);
    glLightfv(GL_LIGHT1, GL_POSITION, fill_pos);
    glLightfv(GL_LIGHT1, GL_DIFFUSE, fill_diffuse);
    glLightfv(GL_LIGHT1, GL_SPECULAR, none);
    glLightfv(GL_LIGHT1, GL_AMBIENT, none);
    glMaterialfv(GL_FRONT_AND_BACK, GL_SPECULAR, mat_specular);
    glMaterialf(GL_FRONT_AND_BACK, GL_SHININESS, 24.0f);
    glEnable(GL_LIGHT0);
    glEnable(GL_LIGHT1);
    glEnable(GL_LIGHTING);
    glEnable(GL_COLOR_MATERIAL);
    glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
}

/* formats a rounded angle without "-0.0" */
static double tidy_deg(double rad) {
    double d = RAD2DEG(rad);
    if (!isfinite(d)) return d;
    return fabs(d) < 0.05 ? 0.0 : d;
}

/* time and angles in the top-left corner */
static void draw_overlay(Renderer *rd, const SimState *s) {
    char text[160];
    snprintf(text, sizeof text, "t=%.3f s  flex %.1f deg  pro %.1f deg", s->time + 0.0, tidy_deg(s->flexion),
             tidy_deg(s->pronation));
    const double *bg = rd->def.background;
    double lum = 0.3 * bg[0] + 0.59 * bg[1] + 0.11 * bg[2];
    const unsigned char dark[3] = {20, 20, 20}, light[3] = {240, 240, 240};
    unsigned char bgc[3];
    for (int k = 0; k < 3; k++) bgc[k] = (unsigned char)lround(255.0 * bg[k]);
    int scale = rd->height / 240 > 1 ? rd->height / 240 : 1;
    draw_text(rd->pixels, rd->width, rd->height, 4 * scale, 4 * scale, scale, text, lum > 0.5 ? dark : light, bgc);
}

int render_draw(Renderer *rd, const ElbowModel *m, const SimState *s, ElbowError *err) {
    if (m != rd->model || s->model != m)
        return elbow_fail(err, ELBOW_EXIT_INTERNAL,
                          "render_draw: the model differs from the one given to render_create "
                          "(the meshes were compiled from that one); this is a bug");
    if (make_current(rd, err)) return err->code;
    const ElbowDef *d = &m->elbow;
    double troch[3], druj[3];
    sim_point_world(s, d->humerus, d->trochlea, troch);
    sim_point_world(s, d->ulna, d->druj, druj);
    camera_set(rd, troch, druj);
    const RenderDef *r = &rd->def;

    /* frame setup */
    glViewport(0, 0, rd->width, rd->height);
    glClearColor((GLclampf)r->background[0], (GLclampf)r->background[1], (GLclampf)r->background[2], 1.0f);
    glClearDepth(1.0);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glDepthFunc(GL_LESS);
    glShadeModel(GL_SMOOTH);
    glEnable(GL_NORMALIZE);
    /* bones (checked closed solids, counter-clockwise) and muscle tubes are closed: skip
     * their back faces, which halves llvmpipe's triangle work */
    glEnable(GL_CULL_FACE);
    glCullFace(GL_BACK);
    glFrontFace(GL_CCW);
    glDisable(GL_DITHER);
    glMatrixMode(GL_PROJECTION);
    glLoadMatrixd(rd->proj);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    setup_lights();
    glLoadMatrixd(rd->view);

    /* ground grid */
    if (r->draw_grid) draw_grid(rd, rd->center);

    /* bones */
    for (int i = 0; i < m->nbodies; i++) {
        if (!rd->body_list[i]) continue;
        double R[9], t[3], M[16];
        sim_body_pose(s, i, R, t);
        m4_from_pose(M, R, t);
        glColor3dv(m->bodies[i].color);
        glPushMatrix();
        glMultMatrixd(M);
        glCallList(rd->body_list[i]);
        glPopMatrix();
    }

    /* muscles, then loads and axes (unit shapes, drawn two-sided) */
    if (r->draw_muscles && m->nmuscles > 0 && s->muscle) draw_muscles(rd, m, s);
    glDisable(GL_CULL_FACE);
    if (r->draw_loads) draw_loads(rd, m, s);
    if (r->draw_axes) draw_axes(rd, m, s);

    glFinish();
    GLenum ge = glGetError();
    if (ge != GL_NO_ERROR)
        return elbow_fail(err, ELBOW_EXIT_RENDER, "render: GL error 0x%04x while drawing t = %g s", (unsigned)ge, s->time);
    /* opaque frame whatever GL left in alpha */
    size_t npx = (size_t)rd->width * (size_t)rd->height;
    for (size_t k = 0; k < npx; k++) rd->pixels[4 * k + 3] = 255;
    if (r->draw_overlay) draw_overlay(rd, s);
    return 0;
}

/* ----------------------------------------------------------------------- PNG --- */

/* the encoding (libpng, zlib level and filters) is frame_writer.c's: the same bytes from
 * here and from its worker threads */
int render_write_png(const Renderer *rd, const char *path, ElbowError *err) {
    return frame_png_write(rd->pixels, rd->width, rd->height, path, err);
}

/* the video (render_assemble_video, ffmpeg) is in render_video.c: it needs no GL, and the
 * renderer itself is a module loaded on first use (render_loader.c) */
