/* Renderer tests: what lands on which pixel, determinism, PNG files, video, RenderDef checks.
 *
 * The model mimics tests/scenes/bare_model.yaml with small closed meshes written to a temp
 * folder: a humerus cylinder above the trochlea, ulna and radius cylinders down to the DRUJ
 * and a flat hand below. Seen from the side camera (eye on +z, the lateral side):
 *
 *        +---------------------+   image; x anterior -> right, y up -> up
 *        |          H          |   H humerus (orange)
 *        |          H          |
 *        |          T----F F F |   T trochlea; flexion 90: forearm F anterior (right)
 *        |          F          |
 *        |          F          |   flexion 0: forearm F hangs down (green)
 *        +---------------------+
 */
#include <png.h>

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "frame_writer.h"
#include "render.h"
#include "run.h"
#include "sim.h"
#include "test.h"
#include "vec3.h"

static const double HUMERUS_COLOR[3] = {0.85, 0.55, 0.25};
static const double FOREARM_COLOR[3] = {0.25, 0.65, 0.30};

static char g_dir[64];
static ElbowModel g_model;
static int g_ready; /* 1 = model loaded, -1 = failed */

/* closed cylinder A -> B of n sides with radii ru, rv across (u, v, w right-handed),
 * counter-clockwise seen from outside; returns 0 on success */
static int write_cylinder(const char *name, const double a[3], const double b[3], double ru, double rv, int n) {
    char path[128];
    snprintf(path, sizeof path, "%s/%s", g_dir, name);
    FILE *f = fopen(path, "w");
    if (!f) return 1;
    double w[3], u[3], v[3], ax[3] = {1, 0, 0};
    v3_sub(w, b, a);
    v3_normalize(w);
    if (fabs(w[0]) > 0.9) v3_set(ax, 0, 1, 0);
    v3_cross(u, ax, w);
    v3_normalize(u);
    v3_cross(v, w, u);
    for (int e = 0; e < 2; e++)
        for (int i = 0; i < n; i++) {
            double t = 2.0 * ELBOW_PI * i / n, p[3];
            v3_copy(p, e ? b : a);
            v3_madd(p, p, u, ru * cos(t));
            v3_madd(p, p, v, rv * sin(t));
            fprintf(f, "v %.9f %.9f %.9f\n", p[0], p[1], p[2]);
        }
    fprintf(f, "v %.9f %.9f %.9f\nv %.9f %.9f %.9f\n", a[0], a[1], a[2], b[0], b[1], b[2]);
    int cb = 2 * n + 1, ct = 2 * n + 2; /* 1-based cap centres */
    for (int i = 0; i < n; i++) {
        int b0 = 1 + i, b1 = 1 + (i + 1) % n, t0 = b0 + n, t1 = b1 + n;
        fprintf(f, "f %d %d %d\nf %d %d %d\n", b0, b1, t1, b0, t1, t0);
        fprintf(f, "f %d %d %d\nf %d %d %d\n", ct, t0, t1, cb, b1, b0);
    }
    return fclose(f) != 0;
}

static void cleanup(void) {
    static const char *const files[] = {"humerus.obj", "ulna.obj", "radius.obj", "hand.obj", "scene.yaml",
                                        "a.png", "b.png", "video.mp4", "frames/frame_000000.png",
                                        "frames/frame_000001.png", "frames/frame_000002.png", "frames"};
    char p[160];
    if (!g_dir[0]) return;
    for (size_t i = 0; i < sizeof files / sizeof files[0]; i++) {
        snprintf(p, sizeof p, "%s/%s", g_dir, files[i]);
        remove(p);
    }
    rmdir(g_dir);
}

/* loads the meshed test model once */
static int setup(void) {
    if (g_ready) return g_ready > 0 ? 0 : 1;
    g_ready = -1;
    snprintf(g_dir, sizeof g_dir, "/tmp/elbow_test_render_XXXXXX");
    if (!mkdtemp(g_dir)) return 1;
    atexit(cleanup);
    const double h0[3] = {0, 0.02, 0}, h1[3] = {0, 0.28, 0};
    const double u0[3] = {0, -0.012, -0.010}, u1[3] = {0, -0.228, -0.004};
    const double r0[3] = {0, -0.012, 0.012}, r1[3] = {0, -0.228, 0.012};
    const double k0[3] = {0, -0.235, 0.004}, k1[3] = {0, -0.33, 0.004};
    if (write_cylinder("humerus.obj", h0, h1, 0.018, 0.018, 32) || write_cylinder("ulna.obj", u0, u1, 0.011, 0.011, 24) ||
        write_cylinder("radius.obj", r0, r1, 0.010, 0.010, 24) || write_cylinder("hand.obj", k0, k1, 0.012, 0.035, 16))
        return 1;
    char path[128];
    snprintf(path, sizeof path, "%s/scene.yaml", g_dir);
    FILE *f = fopen(path, "w");
    if (!f) return 1;
    fprintf(f,
            "model:\n"
            "  bodies:\n"
            "    humerus: {mesh: humerus.obj, density: 1800, color: [%g, %g, %g]}\n"
            "    ulna:    {mesh: ulna.obj, density: 1800, color: [%g, %g, %g]}\n"
            "    radius:  {mesh: radius.obj, density: 1800, color: [%g, %g, %g]}\n"
            "    hand:    {mesh: hand.obj, density: 1100, weld_to: radius, color: [%g, %g, %g]}\n"
            "  elbow:\n"
            "    humerus: humerus\n    ulna: ulna\n    radius: radius\n"
            "    trochlea: [0, 0, -0.010]\n    capitulum: [0, 0, 0.012]\n    druj: [0, -0.228, -0.004]\n"
            "    mesh_pronation_deg: -90\n"
            "experiment:\n  duration: 1\n  initial: {flexion_deg: 0, pronation_deg: 0}\n",
            HUMERUS_COLOR[0], HUMERUS_COLOR[1], HUMERUS_COLOR[2], FOREARM_COLOR[0], FOREARM_COLOR[1],
            FOREARM_COLOR[2], FOREARM_COLOR[0], FOREARM_COLOR[1], FOREARM_COLOR[2], FOREARM_COLOR[0],
            FOREARM_COLOR[1], FOREARM_COLOR[2]);
    if (fclose(f)) return 1;
    ElbowError err = {0};
    if (run_load_model(path, NULL, 0, &g_model, &err)) {
        fprintf(stderr, "setup: %s\n", err.msg);
        return 1;
    }
    g_ready = 1;
    return 0;
}

/* the RenderDef defaults model_init will fill, overlay off so that pixels compare cleanly */
static RenderDef test_def(void) {
    RenderDef r;
    memset(&r, 0, sizeof r);
    r.width = 640;
    r.height = 480;
    r.fps = 30;
    r.view = VIEW_SIDE;
    r.distance = 0.9;
    r.fov_deg = 35;
    v3_set(r.background, 1, 1, 1);
    r.draw_muscles = 1;
    r.draw_loads = 1;
    r.muscle_radius = 0.004;
    r.antialias = 1; /* exact pixels; test_antialias turns it on */
    r.framing = FRAMING_RANGE;
    return r;
}

static const unsigned char *pixel(const Renderer *rd, int x, int y) {
    return render_pixels(rd) + ((size_t)y * (size_t)render_width(rd) + (size_t)x) * 4;
}

/* the pixel a world point lands on; 0 if off screen */
static int pixel_of(const Renderer *rd, const double w[3], int *x, int *y) {
    double px, py;
    if (!render_project(rd, w, &px, &py)) return 0;
    *x = (int)floor(px);
    *y = (int)floor(py);
    return *x >= 0 && *y >= 0 && *x < render_width(rd) && *y < render_height(rd);
}

static int is_background(const unsigned char *p) { return p[0] == 255 && p[1] == 255 && p[2] == 255 && p[3] == 255; }

/* shaded version of colour c: clearly darker than the white background and the same hue
 * (direction of the RGB vector within a few degrees) */
static int is_shade_of(const unsigned char *p, const double c[3]) {
    double q[3] = {p[0], p[1], p[2]}, cc[3] = {c[0], c[1], c[2]};
    if (p[0] > 235 && p[1] > 235 && p[2] > 235) return 0;
    double cosang = v3_dot(q, cc) / (v3_norm(q) * v3_norm(cc));
    return cosang > 0.985;
}

static SimState *make_state(double flexion_deg, double pronation_deg) {
    ElbowError err = {0};
    SimState *s = sim_create(&g_model, &err);
    if (!s) {
        fprintf(stderr, "sim_create: %s\n", err.msg);
        return NULL;
    }
    sim_set_coordinates(s, DEG2RAD(flexion_deg), DEG2RAD(pronation_deg), 0, 0);
    return s;
}

static void world_of(const SimState *s, int body, double x, double y, double z, double out[3]) {
    double p[3] = {x, y, z};
    sim_point_world(s, body, p, out);
}

/* extended arm: humerus and forearm where they project, background in the corners */
static int test_known_pose_pixels(void) {
    ENSURE(setup() == 0);
    ElbowError err = {0};
    RenderDef def = test_def();
    Renderer *rd = render_create(&g_model, &def, &err);
    if (!rd) fprintf(stderr, "%s\n", err.msg);
    ENSURE(rd != NULL);
    SimState *s = make_state(0, 0);
    ENSURE(s != NULL);
    ENSURE(render_draw(rd, &g_model, s, &err) == 0);
    const ElbowDef *d = &g_model.elbow;
    double w[3];
    int x, y;
    /* humerus shaft at three heights */
    for (int k = 0; k < 3; k++) {
        world_of(s, d->humerus, 0, 0.06 + 0.08 * k, 0, w);
        ENSURE(pixel_of(rd, w, &x, &y));
        ENSURE(is_shade_of(pixel(rd, x, y), HUMERUS_COLOR));
    }
    /* forearm: ulna and radius, and the hand welded to the radius */
    world_of(s, d->ulna, 0, -0.12, -0.007, w);
    ENSURE(pixel_of(rd, w, &x, &y));
    ENSURE(is_shade_of(pixel(rd, x, y), FOREARM_COLOR));
    world_of(s, d->radius, 0, -0.06, 0.012, w);
    ENSURE(pixel_of(rd, w, &x, &y));
    ENSURE(is_shade_of(pixel(rd, x, y), FOREARM_COLOR));
    world_of(s, d->radius, 0, -0.29, 0.004, w);
    ENSURE(pixel_of(rd, w, &x, &y));
    ENSURE(is_shade_of(pixel(rd, x, y), FOREARM_COLOR));
    /* lit and shaded: the humerus cylinder is brighter facing the key light than at its rim */
    /* background: corners and beside the arm */
    int W = render_width(rd), H = render_height(rd);
    ENSURE(is_background(pixel(rd, 0, 0)) && is_background(pixel(rd, W - 1, 0)));
    ENSURE(is_background(pixel(rd, 0, H - 1)) && is_background(pixel(rd, W - 1, H - 1)));
    world_of(s, d->humerus, 0.10, 0.10, 0, w);
    ENSURE(pixel_of(rd, w, &x, &y));
    ENSURE(is_background(pixel(rd, x, y)));
    /* smooth shading: across the humerus the shade varies (not one flat colour) */
    world_of(s, d->humerus, 0, 0.15, 0, w);
    ENSURE(pixel_of(rd, w, &x, &y));
    int lo = 255, hi = 0;
    for (int dx = -30; dx <= 30; dx++) {
        const unsigned char *p = pixel(rd, x + dx, y);
        if (is_background(p)) continue;
        lo = p[0] < lo ? p[0] : lo;
        hi = p[0] > hi ? p[0] : hi;
    }
    ENSURE(hi - lo > 20);
    sim_destroy(s);
    render_destroy(rd);
    return 0;
}

/* flexing moves the forearm's pixels and leaves every humerus pixel alone */
static int test_flexion_moves_forearm_only(void) {
    ENSURE(setup() == 0);
    ElbowError err = {0};
    RenderDef def = test_def();
    Renderer *rd = render_create(&g_model, &def, &err);
    ENSURE(rd != NULL);
    int W = render_width(rd), H = render_height(rd);
    unsigned char *ext = malloc((size_t)W * H * 4);
    ENSURE(ext != NULL);
    SimState *s = make_state(0, 0);
    ENSURE(s != NULL);
    const ElbowDef *d = &g_model.elbow;
    double fw_ext[3], elbow_top[3];
    world_of(s, d->ulna, 0, -0.12, -0.007, fw_ext);
    world_of(s, d->humerus, 0, 0.04, 0, elbow_top);
    ENSURE(render_draw(rd, &g_model, s, &err) == 0);
    memcpy(ext, render_pixels(rd), (size_t)W * H * 4);
    int xe, ye, xt, yt;
    ENSURE(pixel_of(rd, fw_ext, &xe, &ye));
    ENSURE(pixel_of(rd, elbow_top, &xt, &yt));
    ENSURE(is_shade_of(ext + ((size_t)ye * W + xe) * 4, FOREARM_COLOR));

    sim_set_coordinates(s, DEG2RAD(90), 0, 0, 0);
    ENSURE_NEAR(s->flexion, DEG2RAD(90), 1e-9);
    ENSURE(render_draw(rd, &g_model, s, &err) == 0);
    /* the old forearm pixel is background now; the forearm is anterior (right) */
    ENSURE(is_background(pixel(rd, xe, ye)));
    double fw_flex[3];
    int xf, yf;
    world_of(s, d->ulna, 0, -0.12, -0.007, fw_flex);
    ENSURE(fw_flex[0] > 0.1);
    ENSURE(pixel_of(rd, fw_flex, &xf, &yf));
    ENSURE(xf > xe + 50);
    ENSURE(is_shade_of(pixel(rd, xf, yf), FOREARM_COLOR));
    ENSURE(!is_shade_of(ext + ((size_t)yf * W + xf) * 4, FOREARM_COLOR));
    /* the humerus, everything above the elbow, is byte-identical */
    size_t changed_above = 0, changed_below = 0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            int diff = memcmp(ext + ((size_t)y * W + x) * 4, pixel(rd, x, y), 4) != 0;
            if (y < yt) changed_above += (size_t)diff;
            else changed_below += (size_t)diff;
        }
    ENSURE(changed_above == 0);
    ENSURE(changed_below > 1000);
    free(ext);
    sim_destroy(s);
    render_destroy(rd);
    return 0;
}

/* a fake muscle: two points in front of the humerus, the state filled by hand.
 * Returns the state's own muscle array so that it can be put back before sim_destroy. */
static MuscleState *fake_muscle(SimState *s, MuscleDef *md, MuscleState *ms, double activation, double tension) {
    const ElbowDef *d = &g_model.elbow;
    memset(md, 0, sizeof *md);
    snprintf(md->name, sizeof md->name, "fake");
    md->law = MUSCLE_LINEAR_HILL;
    md->linear_hill.max_tension = 100.0;
    md->npoints = 2;
    md->neuron = -1;
    const double p[2][3] = {{0.03, 0.22, 0.03}, {0.03, 0.06, 0.03}};
    memset(ms, 0, sizeof *ms);
    ms->nactive = 2;
    for (int k = 0; k < 2; k++) {
        md->points[k].body = d->humerus;
        v3_copy(md->points[k].point, p[k]);
        ms->point_body[k] = d->humerus;
        v3_copy(ms->point_ref[k], p[k]);
        sim_point_world(s, d->humerus, p[k], ms->point_world[k]);
    }
    ms->activation = activation;
    ms->tension = tension;
    MuscleState *own = s->muscle;
    g_model.nmuscles = 1;
    g_model.muscles = md;
    s->muscle = ms;
    return own;
}

static void unfake_muscle(SimState *s, MuscleState *own) {
    g_model.nmuscles = 0;
    g_model.muscles = NULL;
    s->muscle = own;
}

/* counts the pixels of row y that are not background, around column x */
static int row_width(const Renderer *rd, int x, int y, int half) {
    int n = 0;
    for (int dx = -half; dx <= half; dx++)
        if (x + dx >= 0 && x + dx < render_width(rd) && !is_shade_of(pixel(rd, x + dx, y), HUMERUS_COLOR) &&
            !is_background(pixel(rd, x + dx, y)))
            n++;
    return n;
}

/* activation 1 is drawn viridis yellow, 0 viridis dark purple; with muscle_width_by_force the
 * tube thickens with tension */
static int test_muscle_activation_colour(void) {
    ENSURE(setup() == 0);
    ElbowError err = {0};
    RenderDef def = test_def();
    Renderer *rd = render_create(&g_model, &def, &err);
    ENSURE(rd != NULL);
    SimState *s = make_state(0, 0);
    ENSURE(s != NULL);
    MuscleDef md;
    MuscleState ms;
    MuscleState *own = fake_muscle(s, &md, &ms, 1.0, 0.0);
    double mid[3];
    int x, y;
    world_of(s, g_model.elbow.humerus, 0.03, 0.14, 0.03, mid);
    int rc = render_draw(rd, &g_model, s, &err);
    const unsigned char *p = pixel(rd, 0, 0);
    int on = pixel_of(rd, mid, &x, &y);
    if (on) p = pixel(rd, x, y);
    int red = on && p[0] > 120 && p[1] > 100 && p[2] < p[1] / 2; /* yellow (253, 231, 37) shaded */
    if (!red) fprintf(stderr, "  active muscle pixel %d %d %d\n", p[0], p[1], p[2]);
    ms.activation = 0.0;
    int rc2 = render_draw(rd, &g_model, s, &err);
    p = pixel(rd, x, y);
    int blue = p[2] > 30 && p[0] > 2 * p[1] + 10 && p[2] > 2 * p[1] + 10 && p[0] < 150; /* purple (68, 1, 84) shaded */
    if (!blue) fprintf(stderr, "  relaxed muscle pixel %d %d %d\n", p[0], p[1], p[2]);
    /* half way: viridis teal (33, 145, 140), green the largest channel */
    ms.activation = 0.5;
    int rc_mid = render_draw(rd, &g_model, s, &err);
    p = pixel(rd, x, y);
    int teal = rc_mid == 0 && p[1] > p[0] + 40 && p[1] >= p[2];
    if (!teal) fprintf(stderr, "  half-active muscle pixel %d %d %d\n", p[0], p[1], p[2]);
    /* muscle off: the same pixel is the humerus or background */
    RenderDef off = def;
    off.draw_muscles = 0;
    Renderer *rd_off = render_create(&g_model, &off, &err);
    int rc3 = rd_off ? render_draw(rd_off, &g_model, s, &err) : 1;
    int hidden = rd_off && (is_background(pixel(rd_off, x, y)) || is_shade_of(pixel(rd_off, x, y), HUMERUS_COLOR));
    /* width by force */
    RenderDef wide = def;
    wide.muscle_width_by_force = 1;
    Renderer *rd_w = render_create(&g_model, &wide, &err);
    ms.tension = 0.0;
    int rc4 = rd_w ? render_draw(rd_w, &g_model, s, &err) : 1;
    int w_slack = rd_w ? row_width(rd_w, x, y, 40) : 0;
    ms.tension = 100.0;
    int rc5 = rd_w ? render_draw(rd_w, &g_model, s, &err) : 1;
    int w_full = rd_w ? row_width(rd_w, x, y, 40) : 0;
    unfake_muscle(s, own);
    render_destroy(rd_w);
    render_destroy(rd_off);
    render_destroy(rd);
    sim_destroy(s);
    ENSURE(rc == 0 && rc2 == 0 && rc3 == 0 && rc4 == 0 && rc5 == 0);
    ENSURE(on);
    ENSURE(red);
    ENSURE(blue);
    ENSURE(teal);
    ENSURE(hidden);
    ENSURE(w_slack >= 2);
    ENSURE(w_full > 2 * w_slack);
    return 0;
}

/* label ink pixels (dark green, 10 90 25) in the rectangle */
static int label_pixels(const Renderer *rd, int x0, int y0, int x1, int y1) {
    int n = 0;
    for (int y = y0 < 0 ? 0 : y0; y < y1 && y < render_height(rd); y++)
        for (int x = x0 < 0 ? 0 : x0; x < x1 && x < render_width(rd); x++) {
            const unsigned char *p = pixel(rd, x, y);
            n += p[0] == 10 && p[1] == 90 && p[2] == 25;
        }
    return n;
}

/* an external load acting from t = 0 is a green arrow from its point along the force in the
 * first frame (a fresh state, before any step), labelled with its magnitude in N beside the
 * tip; none when draw_loads = 0; a load starting later has no arrow at t = 0 */
static int test_load_arrow(void) {
    ENSURE(setup() == 0);
    ElbowError err = {0};
    RenderDef def = test_def();
    int hand = model_find_body(&g_model, "hand");
    ENSURE(hand >= 0);
    g_model.nloads = 1;
    memset(&g_model.loads[0], 0, sizeof g_model.loads[0]);
    g_model.loads[0].body = hand;
    v3_set(g_model.loads[0].point, 0, -0.30, 0.004);
    v3_set(g_model.loads[0].force, 0, -15, 0); /* 15 cm arrow */
    g_model.loads[0].profile = LOAD_CONSTANT;
    g_model.loads[0].start = 0.0;
    g_model.loads[0].end = INFINITY;
    Renderer *rd = render_create(&g_model, &def, &err);
    ENSURE(rd != NULL);
    SimState *s = make_state(90, 0);
    ENSURE(s != NULL);
    ENSURE(s->time == 0.0);
    double p[3], q[3], beyond[3], tip[3];
    world_of(s, hand, 0, -0.30, 0.004, p);
    v3_copy(q, p);
    q[1] -= 0.08;
    v3_copy(beyond, p);
    beyond[1] -= 0.20;
    v3_copy(tip, p);
    tip[1] -= 0.15;
    int x, y, xb, yb, xt, yt;
    int rc = render_draw(rd, &g_model, s, &err);
    int on = pixel_of(rd, q, &x, &y) && pixel_of(rd, beyond, &xb, &yb) && pixel_of(rd, tip, &xt, &yt);
    const unsigned char *c = pixel(rd, x, y);
    int green = on && c[1] > 80 && c[1] > 2 * c[0] && c[1] > 2 * c[2];
    if (!green) fprintf(stderr, "  arrow pixel %d %d %d\n", c[0], c[1], c[2]);
    int past_tip = on && is_background(pixel(rd, xb, yb));
    /* "15 N" beside the tip: label ink within 80 px of it */
    int label = on ? label_pixels(rd, xt - 80, yt - 20, xt + 80, yt + 20) : 0;
    RenderDef off = def;
    off.draw_loads = 0;
    Renderer *rd_off = render_create(&g_model, &off, &err);
    int rc2 = rd_off ? render_draw(rd_off, &g_model, s, &err) : 1;
    int gone = rd_off && is_background(pixel(rd_off, x, y));
    int no_label = rd_off && label_pixels(rd_off, 0, 0, render_width(rd_off), render_height(rd_off)) == 0;
    /* a step load from t = 1 s: no arrow and no label at t = 0 */
    g_model.loads[0].profile = LOAD_STEP;
    g_model.loads[0].start = 1.0;
    int rc3 = render_draw(rd, &g_model, s, &err);
    int later = is_background(pixel(rd, x, y)) && label_pixels(rd, 0, 0, render_width(rd), render_height(rd)) == 0;
    g_model.nloads = 0;
    render_destroy(rd_off);
    render_destroy(rd);
    sim_destroy(s);
    ENSURE(rc == 0 && rc2 == 0 && rc3 == 0);
    ENSURE(green);
    ENSURE(past_tip);
    if (label < 20) fprintf(stderr, "  %d label pixels near the tip\n", label);
    ENSURE(label >= 20);
    ENSURE(gone);
    ENSURE(no_label);
    ENSURE(later);
    return 0;
}

/* the text overlay writes dark pixels in the top-left corner that depend on the state */
static int test_overlay(void) {
    ENSURE(setup() == 0);
    ElbowError err = {0};
    RenderDef def = test_def();
    def.draw_overlay = 1;
    Renderer *rd = render_create(&g_model, &def, &err);
    ENSURE(rd != NULL);
    SimState *s = make_state(30, 10);
    ENSURE(s != NULL);
    ENSURE(render_draw(rd, &g_model, s, &err) == 0);
    int W = render_width(rd);
    size_t box = (size_t)W * 30 * 4;
    unsigned char *a = malloc(box);
    ENSURE(a != NULL);
    memcpy(a, render_pixels(rd), box);
    int dark = 0;
    for (int y = 0; y < 30; y++)
        for (int x = 0; x < 400; x++) dark += pixel(rd, x, y)[0] < 60;
    ENSURE(dark > 200);
    sim_set_coordinates(s, DEG2RAD(31), DEG2RAD(10), 0, 0);
    ENSURE(render_draw(rd, &g_model, s, &err) == 0);
    ENSURE(memcmp(a, render_pixels(rd), box) != 0);
    free(a);
    sim_destroy(s);
    render_destroy(rd);
    return 0;
}

/* the same state renders to the same bytes, in one renderer and in a fresh one; axes and
 * grid on to cover every drawing path */
static int test_deterministic_frames(void) {
    ENSURE(setup() == 0);
    ElbowError err = {0};
    RenderDef def = test_def();
    def.draw_axes = 1;
    def.draw_grid = 1;
    def.draw_overlay = 1;
    Renderer *rd = render_create(&g_model, &def, &err);
    ENSURE(rd != NULL);
    SimState *s = make_state(60, 40);
    ENSURE(s != NULL);
    size_t n = (size_t)render_width(rd) * render_height(rd) * 4;
    unsigned char *a = malloc(n);
    ENSURE(a != NULL);
    ENSURE(render_draw(rd, &g_model, s, &err) == 0);
    memcpy(a, render_pixels(rd), n);
    sim_set_coordinates(s, DEG2RAD(10), 0, 0, 0);
    ENSURE(render_draw(rd, &g_model, s, &err) == 0);
    ENSURE(memcmp(a, render_pixels(rd), n) != 0);
    sim_set_coordinates(s, DEG2RAD(60), DEG2RAD(40), 0, 0);
    ENSURE(render_draw(rd, &g_model, s, &err) == 0);
    ENSURE(memcmp(a, render_pixels(rd), n) == 0);
    Renderer *rd2 = render_create(&g_model, &def, &err);
    ENSURE(rd2 != NULL);
    ENSURE(render_draw(rd2, &g_model, s, &err) == 0);
    ENSURE(memcmp(a, render_pixels(rd2), n) == 0);
    for (size_t k = 3; k < n; k += 4) ENSURE(render_pixels(rd2)[k] == 255);
    render_destroy(rd2);
    free(a);
    sim_destroy(s);
    render_destroy(rd);
    return 0;
}

static unsigned char *read_file_bytes(const char *path, long *len) {
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    fseek(f, 0, SEEK_END);
    *len = ftell(f);
    fseek(f, 0, SEEK_SET);
    unsigned char *b = malloc((size_t)*len + 1);
    if (b && fread(b, 1, (size_t)*len, f) != (size_t)*len) {
        free(b);
        b = NULL;
    }
    fclose(f);
    return b;
}

/* PNG: RGB 8-bit of the frame, identical bytes twice, an error for an unwritable path */
static int test_png(void) {
    ENSURE(setup() == 0);
    ElbowError err = {0};
    RenderDef def = test_def();
    def.width = 321; /* odd sizes for the row stride */
    def.height = 243;
    def.draw_overlay = 1;
    Renderer *rd = render_create(&g_model, &def, &err);
    ENSURE(rd != NULL);
    SimState *s = make_state(45, 0);
    ENSURE(s != NULL);
    ENSURE(render_draw(rd, &g_model, s, &err) == 0);
    char pa[128], pb[128];
    snprintf(pa, sizeof pa, "%s/a.png", g_dir);
    snprintf(pb, sizeof pb, "%s/b.png", g_dir);
    ENSURE(render_write_png(rd, pa, &err) == 0);
    ENSURE(render_write_png(rd, pb, &err) == 0);
    long la = 0, lb = 0;
    unsigned char *ba = read_file_bytes(pa, &la), *bb = read_file_bytes(pb, &lb);
    ENSURE(ba && bb && la > 100 && la == lb && memcmp(ba, bb, (size_t)la) == 0);
    free(ba);
    free(bb);
    /* decode and compare with the frame */
    png_image img;
    memset(&img, 0, sizeof img);
    img.version = PNG_IMAGE_VERSION;
    ENSURE(png_image_begin_read_from_file(&img, pa));
    ENSURE(img.width == 321 && img.height == 243);
    ENSURE((img.format & PNG_FORMAT_FLAG_ALPHA) == 0);
    img.format = PNG_FORMAT_RGB;
    unsigned char *rgb = malloc(PNG_IMAGE_SIZE(img));
    ENSURE(rgb != NULL);
    ENSURE(png_image_finish_read(&img, NULL, rgb, 0, NULL));
    size_t mismatches = 0;
    for (int y = 0; y < 243; y++)
        for (int x = 0; x < 321; x++)
            mismatches += memcmp(rgb + ((size_t)y * 321 + x) * 3, pixel(rd, x, y), 3) != 0;
    free(rgb);
    ENSURE(mismatches == 0);
    /* unwritable */
    ElbowError e2 = {0};
    ENSURE(render_write_png(rd, "/proc/nonexistent/x.png", &e2) != 0);
    ENSURE(e2.code == ELBOW_EXIT_OUTPUT);
    ENSURE(strstr(e2.msg, "/proc/nonexistent/x.png") != NULL);
    sim_destroy(s);
    render_destroy(rd);
    return 0;
}

/* the threaded writer (frame_writer.h, as run.c uses it): 12 frames of different poses,
 * submitted while the next is drawn, give files byte-identical to render_write_png's
 * single-thread ones, whose decoded pixels equal the frame; a failed write (a frame path in
 * a missing folder) is reported by submit/finish with its path */
static int test_threaded_png(void) {
    ENSURE(setup() == 0);
    ElbowError err = {0};
    RenderDef def = test_def();
    def.draw_overlay = 1;
    Renderer *rd = render_create(&g_model, &def, &err);
    ENSURE(rd != NULL);
    int w = render_width(rd), h = render_height(rd);
    FrameWriter *fw = frame_writer_create(w, h, 2, 4, &err);
    ENSURE(fw != NULL);
    enum { N = 12 };
    for (int k = 0; k < N; k++) {
        SimState *s = make_state(10 + 10 * k, 5 * k);
        ENSURE(s && render_draw(rd, &g_model, s, &err) == 0);
        char pt[128], ps[128];
        snprintf(pt, sizeof pt, "%s/t%02d.png", g_dir, k);
        snprintf(ps, sizeof ps, "%s/s%02d.png", g_dir, k);
        ENSURE(frame_writer_submit(fw, render_pixels(rd), pt) == 0);
        ENSURE(render_write_png(rd, ps, &err) == 0);
        /* the single-thread file decodes to this frame */
        png_image img;
        memset(&img, 0, sizeof img);
        img.version = PNG_IMAGE_VERSION;
        ENSURE(png_image_begin_read_from_file(&img, ps));
        img.format = PNG_FORMAT_RGB;
        unsigned char *rgb = malloc(PNG_IMAGE_SIZE(img));
        ENSURE(rgb && png_image_finish_read(&img, NULL, rgb, 0, NULL));
        size_t bad = 0;
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++) bad += memcmp(rgb + ((size_t)y * (size_t)w + (size_t)x) * 3, pixel(rd, x, y), 3) != 0;
        free(rgb);
        ENSURE(bad == 0);
        sim_destroy(s);
    }
    ENSURE(frame_writer_finish(fw, &err) == 0);
    for (int k = 0; k < N; k++) {
        char pt[128], ps[128];
        snprintf(pt, sizeof pt, "%s/t%02d.png", g_dir, k);
        snprintf(ps, sizeof ps, "%s/s%02d.png", g_dir, k);
        long lt = 0, ls = 0;
        unsigned char *bt = read_file_bytes(pt, &lt), *bs = read_file_bytes(ps, &ls);
        ENSURE(bt && bs && lt > 100 && lt == ls && memcmp(bt, bs, (size_t)lt) == 0);
        free(bt);
        free(bs);
    }
    /* a frame that cannot be written: the first failure comes back with its path */
    ENSURE(frame_writer_submit(fw, render_pixels(rd), "/proc/nonexistent/f.png") == 0);
    ElbowError e2 = {0};
    ENSURE(frame_writer_finish(fw, &e2) == ELBOW_EXIT_OUTPUT && strstr(e2.msg, "/proc/nonexistent/f.png"));
    ENSURE(frame_writer_submit(fw, render_pixels(rd), "/tmp/never-written.png") == -1);
    frame_writer_destroy(fw);
    render_destroy(rd);
    return 0;
}

/* every mesh vertex of the bodies at the given pose projects inside the frame */
static int all_in_frame(const Renderer *rd, const SimState *s) {
    for (int i = 0; i < g_model.nbodies; i++) {
        const Mesh *me = &g_model.meshes[i];
        for (int v = 0; v < me->nvertices; v++) {
            double w[3], px, py;
            sim_point_world(s, i, me->vertices + 3 * v, w);
            if (!render_project(rd, w, &px, &py)) return 0;
            if (px < 0 || py < 0 || px > render_width(rd) || py > render_height(rd)) return 0;
        }
    }
    return 1;
}

/* named views aim at the arm's centre and, from render_fit_distance, show the whole arm at
 * both flexion limits; screen directions; points behind the eye are rejected */
static int test_project(void) {
    ENSURE(setup() == 0);
    ElbowError err = {0};
    RenderDef def = test_def();
    Renderer *rd = render_create(&g_model, &def, &err);
    ENSURE(rd != NULL);
    SimState *s = make_state(0, 0);
    ENSURE(s != NULL);
    ENSURE(render_draw(rd, &g_model, s, &err) == 0);
    double t[3], px, py;
    render_view_target(rd, t);
    ENSURE(render_project(rd, t, &px, &py));
    ENSURE_NEAR(px, 320, 1e-6);
    ENSURE_NEAR(py, 240, 1e-6);
    /* the target lies between the trochlea and the reach of the flexed forearm */
    double troch[3];
    world_of(s, g_model.elbow.humerus, g_model.elbow.trochlea[0], g_model.elbow.trochlea[1], g_model.elbow.trochlea[2], troch);
    ENSURE(fabs(t[1] - troch[1]) < 0.15 && t[0] > troch[0] && t[0] < troch[0] + 0.25);
    /* +x (anterior) is to the right, +y up, in the side view */
    double a[3] = {t[0] + 0.1, t[1] + 0.1, t[2]};
    ENSURE(render_project(rd, a, &px, &py));
    ENSURE(px > 320 && py < 240);
    double behind[3] = {t[0], t[1], t[2] + 1.5};
    ENSURE(render_project(rd, behind, &px, &py) == 0);
    /* front view: lateral (+z) is to the left seen from anterior; top view: anterior up */
    RenderDef fr = def;
    fr.view = VIEW_FRONT;
    Renderer *rf = render_create(&g_model, &fr, &err);
    ENSURE(rf != NULL);
    ENSURE(render_draw(rf, &g_model, s, &err) == 0);
    double lat[3] = {t[0], t[1], t[2] + 0.1};
    ENSURE(render_project(rf, lat, &px, &py));
    ENSURE(px < 320);
    render_destroy(rf);
    RenderDef tp = def;
    tp.view = VIEW_TOP;
    Renderer *rt = render_create(&g_model, &tp, &err);
    ENSURE(rt != NULL);
    ENSURE(render_draw(rt, &g_model, s, &err) == 0);
    double ant[3] = {t[0] + 0.1, t[1], t[2]};
    ENSURE(render_project(rt, ant, &px, &py));
    ENSURE(py < 240);
    render_destroy(rt);
    /* at the fit distance every named view shows the whole arm at both flexion limits */
    const CameraView views[4] = {VIEW_SIDE, VIEW_FRONT, VIEW_TOP, VIEW_FOLLOW};
    for (int v = 0; v < 4; v++) {
        RenderDef fit = def;
        fit.view = views[v];
        double dfit = render_fit_distance(&g_model, &fit);
        ENSURE(dfit > 0.3 && dfit < 3.0);
        fit.distance = (v % 2) ? 0.0 : dfit; /* 0 = fit */
        Renderer *rv = render_create(&g_model, &fit, &err);
        ENSURE(rv != NULL);
        const double flex[3] = {g_model.elbow.flexion_min, 1.0, g_model.elbow.flexion_max};
        for (int k = 0; k < 3; k++) {
            sim_set_coordinates(s, flex[k], g_model.elbow.pronation_max, 0, 0);
            ENSURE(render_draw(rv, &g_model, s, &err) == 0);
            if (!all_in_frame(rv, s)) fprintf(stderr, "  view %d at %.3f m, flexion %.2f: arm leaves the frame\n", (int)views[v], fit.distance, flex[k]);
            ENSURE(all_in_frame(rv, s));
        }
        render_destroy(rv);
    }
    /* follow: the forearm midpoint (trochlea..DRUJ) stays centred when flexed */
    RenderDef fo = def;
    fo.view = VIEW_FOLLOW;
    Renderer *rw = render_create(&g_model, &fo, &err);
    ENSURE(rw != NULL);
    sim_set_coordinates(s, DEG2RAD(100), 0, 0, 0);
    ENSURE(render_draw(rw, &g_model, s, &err) == 0);
    double tw[3], uw[3], m[3];
    world_of(s, g_model.elbow.humerus, g_model.elbow.trochlea[0], g_model.elbow.trochlea[1], g_model.elbow.trochlea[2], tw);
    world_of(s, g_model.elbow.ulna, g_model.elbow.druj[0], g_model.elbow.druj[1], g_model.elbow.druj[2], uw);
    v3_add(m, tw, uw);
    v3_scale(m, m, 0.5);
    ENSURE(render_project(rw, m, &px, &py));
    ENSURE_NEAR(px, 320, 1e-6);
    ENSURE_NEAR(py, 240, 1e-6);
    render_destroy(rw);
    sim_destroy(s);
    render_destroy(rd);
    return 0;
}

/* a bad RenderDef fails with ELBOW_EXIT_SCENE and the key's name; render_create refuses it */
static int test_check_def(void) {
    ElbowError err = {0};
    RenderDef ok = test_def();
    ENSURE(render_check_def(&ok, &err) == 0);
    struct {
        const char *key;
        RenderDef r;
    } bad[12];
    int n = 0;
    for (int k = 0; k < 12; k++) bad[k].r = ok;
    bad[n].key = "render.width";       bad[n++].r.width = 0;
    bad[n].key = "render.height";      bad[n++].r.height = 9000;
    bad[n].key = "render.fps";         bad[n++].r.fps = 0;
    bad[n].key = "render.fov_deg"; bad[n++].r.fov_deg = 0;
    bad[n].key = "render.fov_deg"; bad[n++].r.fov_deg = 170;
    bad[n].key = "render.distance"; bad[n++].r.distance = -1;
    bad[n].key = "render.background";  bad[n++].r.background[1] = 1.5;
    /* custom camera: eye at the target, up along the view, a NaN */
    RenderDef c = ok;
    c.view = VIEW_CUSTOM;
    v3_set(c.eye, 0, 0, 1);
    v3_set(c.target, 0, 0, 0);
    v3_set(c.up, 0, 1, 0);
    ENSURE(render_check_def(&c, &err) == 0);
    bad[n].key = "render.camera.eye";  bad[n].r = c; v3_set(bad[n++].r.eye, 0, 0, 0);
    bad[n].key = "render.camera.up";   bad[n].r = c; v3_set(bad[n++].r.up, 0, 0, -2);
    bad[n].key = "render.camera.up";   bad[n].r = c; v3_set(bad[n++].r.up, 0, 0, 0);
    bad[n].key = "render.camera.target"; bad[n].r = c; bad[n++].r.target[0] = NAN;
    for (int k = 0; k < n; k++) {
        ElbowError e = {0};
        int rc = render_check_def(&bad[k].r, &e);
        if (rc != ELBOW_EXIT_SCENE || e.code != ELBOW_EXIT_SCENE || strncmp(e.msg, bad[k].key, strlen(bad[k].key)) != 0)
            fprintf(stderr, "  case %d (%s): rc %d, msg '%s'\n", k, bad[k].key, rc, e.msg);
        ENSURE(rc == ELBOW_EXIT_SCENE && e.code == ELBOW_EXIT_SCENE);
        ENSURE(strncmp(e.msg, bad[k].key, strlen(bad[k].key)) == 0);
    }
    ENSURE(setup() == 0);
    ElbowError e = {0};
    ENSURE(render_create(&g_model, &bad[0].r, &e) == NULL);
    ENSURE(e.code == ELBOW_EXIT_SCENE && strstr(e.msg, "render.width"));
    return 0;
}

/* ffmpeg on PATH: three frames become an mp4; without ffmpeg: 1 and a message, frames kept */
static int test_video(void) {
    ENSURE(setup() == 0);
    char frames[128], out[128], path[200];
    snprintf(frames, sizeof frames, "%s/frames", g_dir);
    snprintf(out, sizeof out, "%s/video.mp4", g_dir);
    ENSURE(mkdir(frames, 0777) == 0 || errno == EEXIST);
    ElbowError err = {0};
    RenderDef def = test_def();
    def.width = 161; /* odd: needs padding for yuv420p */
    def.height = 120;
    def.draw_overlay = 1;
    Renderer *rd = render_create(&g_model, &def, &err);
    ENSURE(rd != NULL);
    SimState *s = make_state(0, 0);
    ENSURE(s != NULL);
    for (int k = 0; k < 3; k++) {
        sim_set_coordinates(s, DEG2RAD(30.0 * k), 0, 0, 0);
        s->time = k / def.fps;
        ENSURE(render_draw(rd, &g_model, s, &err) == 0);
        snprintf(path, sizeof path, "%s/frame_%06d.png", frames, k);
        ENSURE(render_write_png(rd, path, &err) == 0);
    }
    sim_destroy(s);
    render_destroy(rd);
    /* no ffmpeg: PATH without it */
    const char *old = getenv("PATH");
    char *saved = old ? strdup(old) : NULL;
    setenv("PATH", "/nonexistent-dir", 1);
    ElbowError e1 = {0};
    int rc1 = render_assemble_video(frames, def.fps, out, &e1);
    if (saved) setenv("PATH", saved, 1);
    else unsetenv("PATH");
    free(saved);
    ENSURE(rc1 == 1);
    ENSURE(strstr(e1.msg, "ffmpeg") && strstr(e1.msg, frames));
    struct stat st;
    ENSURE(stat(path, &st) == 0); /* frames kept */
    /* with ffmpeg (skipped where it is not installed) */
    ElbowError e2 = {0};
    int rc2 = render_assemble_video(frames, def.fps, out, &e2);
    if (rc2 == 1) {
        printf("  (ffmpeg not on PATH: video assembly not exercised)\n");
        return 0;
    }
    if (rc2) fprintf(stderr, "  %s\n", e2.msg);
    ENSURE(rc2 == 0);
    ENSURE(stat(out, &st) == 0 && st.st_size > 100);
    /* an empty folder is an error, not a crash */
    ElbowError e3 = {0};
    ENSURE(render_assemble_video(g_dir, def.fps, out, &e3) == ELBOW_EXIT_RENDER);
    ENSURE(strstr(e3.msg, "no frame_") != NULL);
    return 0;
}

/* the shipped scene (meshes, nine muscles with wrapping paths through path_polyline): relaxed
 * muscles are viridis dark purple, fully active ones viridis yellow, and nothing else on
 * screen is */
static int test_shipped_scene(void) {
    static ElbowModel m;
    if (access("scenes/elbow.yaml", R_OK) != 0) {
        printf("  (scenes/elbow.yaml not found: skipped)\n");
        return 0;
    }
    ElbowError err = {0};
    if (run_load_model("scenes/elbow.yaml", NULL, 0, &m, &err)) fprintf(stderr, "  %s\n", err.msg);
    ENSURE(err.code == 0);
    ENSURE(m.nmuscles > 0);
    SimState *s = sim_create(&m, &err);
    ENSURE(s != NULL);
    RenderDef def = test_def();
    def.distance = 0; /* fit the arm */
    Renderer *rd = render_create(&m, &def, &err);
    ENSURE(rd != NULL);
    int counts[2][2] = {{0, 0}, {0, 0}}; /* [activation 0/1][blue, red] */
    for (int pass = 0; pass < 2; pass++) {
        for (int i = 0; i < m.nmuscles; i++) s->muscle[i].activation = pass;
        ENSURE(render_draw(rd, &m, s, &err) == 0);
        for (int y = 0; y < render_height(rd); y++)
            for (int x = 0; x < render_width(rd); x++) {
                const unsigned char *p = pixel(rd, x, y);
                counts[pass][0] += p[2] > 30 && p[0] > 2 * p[1] + 10 && p[2] > 2 * p[1] + 10;
                counts[pass][1] += p[0] > 120 && p[1] > 100 && p[2] < p[1] / 2;
            }
    }
    render_destroy(rd);
    sim_destroy(s);
    model_free(&m);
    ENSURE(counts[0][0] > 300 && counts[0][1] == 0);
    ENSURE(counts[1][1] > 300 && counts[1][0] == 0);
    return 0;
}

/* ---------------------------------------------------------------- issue 17 --- */

static ElbowModel g_shipped;
static int g_shipped_ready; /* 1 = loaded, -1 = failed or missing */

/* the shipped scene (scenes/elbow.yaml, run from the source folder), loaded once; NULL if absent */
static ElbowModel *shipped(void) {
    if (!g_shipped_ready) {
        g_shipped_ready = -1;
        ElbowError err = {0};
        if (access("scenes/elbow.yaml", R_OK) == 0 && run_load_model("scenes/elbow.yaml", NULL, 0, &g_shipped, &err) == 0)
            g_shipped_ready = 1;
        else if (err.code) fprintf(stderr, "  %s\n", err.msg);
    }
    return g_shipped_ready > 0 ? &g_shipped : NULL;
}

/* projected bounding box [px] of every mesh vertex of m in state s: x0, y0, x1, y1 (grown);
 * returns 0 if a vertex is behind the camera */
static int project_box(const Renderer *rd, const ElbowModel *m, const SimState *s, double b[4]) {
    for (int i = 0; i < m->nbodies; i++)
        for (int v = 0; v < m->meshes[i].nvertices; v++) {
            double w[3], px, py;
            sim_point_world(s, i, m->meshes[i].vertices + 3 * v, w);
            if (!render_project(rd, w, &px, &py)) return 0;
            b[0] = fmin(b[0], px);
            b[1] = fmin(b[1], py);
            b[2] = fmax(b[2], px);
            b[3] = fmax(b[3], py);
        }
    return 1;
}

/* Auto-framing of the shipped arm, overlay on (text band on top, colour bar band below):
 * range framing (side, front, top): over the range of motion (9 flexions x 3 pronations, the
 * poses the renderer fits) every vertex lies inside the frame box, which has margins and lies
 * between the bands, the arm spans the box in one direction (>= 95%) and is centred in it;
 * pose framing: the same for one pose; and no overlay text pixel lands in the box */
static int test_framing(void) {
    ElbowModel *m = shipped();
    if (!m) {
        printf("  (scenes/elbow.yaml not found: skipped)\n");
        return 0;
    }
    ElbowError err = {0};
    SimState *s = sim_create(m, &err);
    ENSURE(s != NULL);
    const CameraView views[3] = {VIEW_SIDE, VIEW_FRONT, VIEW_TOP};
    for (int v = 0; v < 3; v++)
        for (int framing = 0; framing < 2; framing++) {
            RenderDef def = test_def();
            def.view = views[v];
            def.distance = 0;
            def.draw_overlay = 1;
            def.framing = framing ? FRAMING_POSE : FRAMING_RANGE;
            Renderer *rd = render_create(m, &def, &err);
            ENSURE(rd != NULL);
            int box[4], top, bottom, W = render_width(rd), H = render_height(rd);
            render_frame_box(rd, box, &top, &bottom);
            ENSURE(top >= 20 && bottom >= 20); /* text band, colour bar band (muscles) */
            ENSURE(box[0] >= 10 && box[2] <= W - 10 && box[1] >= top + 10 && box[3] <= H - bottom - 10);
            double b[4] = {INFINITY, INFINITY, -INFINITY, -INFINITY};
            if (framing) {
                sim_set_coordinates(s, DEG2RAD(70), DEG2RAD(20), 0, 0);
                ENSURE(render_draw(rd, m, s, &err) == 0);
                ENSURE(project_box(rd, m, s, b));
            } else {
                ENSURE(render_draw(rd, m, s, &err) == 0);
                const ElbowDef *d = &m->elbow;
                for (int fi = 0; fi < 9; fi++)
                    for (int pi = 0; pi < 3; pi++) {
                        double pro = pi == 0 ? d->pronation_min : pi == 1 ? 0.0 : d->pronation_max;
                        sim_set_coordinates(s, d->flexion_min + (d->flexion_max - d->flexion_min) * fi / 8.0, pro, 0, 0);
                        ENSURE(project_box(rd, m, s, b));
                    }
            }
            double bw = box[2] - box[0], bh = box[3] - box[1];
            double fill = fmax((b[2] - b[0]) / bw, (b[3] - b[1]) / bh);
            double cx = 0.5 * (b[0] + b[2]) - 0.5 * (box[0] + box[2]), cy = 0.5 * (b[1] + b[3]) - 0.5 * (box[1] + box[3]);
            int inside = b[0] >= box[0] - 0.5 && b[2] <= box[2] + 0.5 && b[1] >= box[1] - 0.5 && b[3] <= box[3] + 0.5;
            if (!inside || fill < 0.95 || fill > 1.0 + 1e-6 || fabs(cx) > 0.02 * bw || fabs(cy) > 0.02 * bh)
                fprintf(stderr, "  view %d framing %d: arm box %.1f %.1f %.1f %.1f, frame box %d %d %d %d, fill %.3f\n",
                        (int)views[v], framing, b[0], b[1], b[2], b[3], box[0], box[1], box[2], box[3], fill);
            ENSURE(inside);
            ENSURE(fill >= 0.95 && fill <= 1.0 + 1e-6);
            ENSURE(fabs(cx) <= 0.02 * bw && fabs(cy) <= 0.02 * bh);
            /* the overlay text (ink 20 20 20) is in the top band, none of it in the frame box */
            int in_band = 0, in_box = 0;
            for (int y = 0; y < H; y++)
                for (int x = 0; x < W; x++) {
                    const unsigned char *p = pixel(rd, x, y);
                    if (p[0] != 20 || p[1] != 20 || p[2] != 20) continue;
                    in_band += y < top;
                    in_box += x >= box[0] && x < box[2] && y >= box[1] && y < box[3];
                }
            ENSURE(in_band > 200);
            ENSURE(in_box == 0);
            render_destroy(rd);
        }
    sim_destroy(s);
    return 0;
}

/* mean absolute difference per channel of two RGBA frames of n pixels */
static double frame_error(const unsigned char *a, const unsigned char *b, size_t n) {
    double e = 0.0;
    for (size_t k = 0; k < n; k++)
        for (int c = 0; c < 3; c++) e += fabs((double)a[4 * k + c] - (double)b[4 * k + c]);
    return e / (3.0 * (double)n);
}

/* Anti-aliasing reduces edge aliasing measurably: against a reference rendered at 4x the
 * size and box-filtered down (16 samples a pixel), the 2x2-supersampled frame is at most 70%
 * as far off as the aliased one (measured: 59%; coverage error of n samples ~ 1/sqrt(n)) */
static int test_antialias(void) {
    ENSURE(setup() == 0);
    ElbowError err = {0};
    SimState *s = make_state(60, 30);
    ENSURE(s != NULL);
    RenderDef def = test_def();
    Renderer *r1 = render_create(&g_model, &def, &err);
    def.antialias = 2;
    Renderer *r2 = render_create(&g_model, &def, &err);
    RenderDef big = test_def();
    big.width *= 4;
    big.height *= 4;
    Renderer *rr = render_create(&g_model, &big, &err);
    ENSURE(r1 && r2 && rr);
    ENSURE(render_draw(r1, &g_model, s, &err) == 0);
    ENSURE(render_draw(r2, &g_model, s, &err) == 0);
    ENSURE(render_draw(rr, &g_model, s, &err) == 0);
    int W = render_width(r1), H = render_height(r1);
    size_t n = (size_t)W * H;
    unsigned char *ref = malloc(n * 4);
    ENSURE(ref != NULL);
    const unsigned char *R = render_pixels(rr);
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
            for (int c = 0; c < 4; c++) {
                unsigned acc = 8;
                for (int j = 0; j < 4; j++)
                    for (int i = 0; i < 4; i++) acc += R[(((size_t)(4 * y + j)) * (size_t)(4 * W) + (size_t)(4 * x + i)) * 4 + c];
                ref[4 * ((size_t)y * W + x) + c] = (unsigned char)(acc / 16);
            }
    double e1 = frame_error(render_pixels(r1), ref, n), e2 = frame_error(render_pixels(r2), ref, n), t1[3], t2[3];
    render_view_target(r1, t1);
    render_view_target(rr, t2);
    ENSURE(v3_dist(t1, t2) < 1e-9); /* the same camera */
    printf("  mean |error| vs 16-sample reference: aliased %.4f, 2x2 supersampled %.4f\n", e1, e2);
    free(ref);
    render_destroy(r1);
    render_destroy(r2);
    render_destroy(rr);
    sim_destroy(s);
    ENSURE(e1 > 0.05);
    ENSURE(e2 < 0.7 * e1);
    return 0;
}

/* The activation colour bar: with muscles and the overlay, the bottom band holds a ramp from
 * viridis(0) = (68, 1, 84) to viridis(1) = (253, 231, 37), brightening left to right, and the
 * label "activation" in ink; without muscles there is no bottom band and no ramp */
static int test_colorbar(void) {
    ElbowModel *m = shipped();
    if (!m) {
        printf("  (scenes/elbow.yaml not found: skipped)\n");
        return 0;
    }
    ElbowError err = {0};
    SimState *s = sim_create(m, &err);
    ENSURE(s != NULL);
    RenderDef def = test_def();
    def.distance = 0;
    def.draw_overlay = 1;
    int found[2] = {0, 0}, ink[2] = {0, 0};
    for (int pass = 0; pass < 2; pass++) {
        int nm = m->nmuscles;
        if (pass) m->nmuscles = 0;
        Renderer *rd = render_create(m, &def, &err);
        ENSURE(rd != NULL);
        ENSURE(render_draw(rd, m, s, &err) == 0);
        int box[4], top, bottom, W = render_width(rd), H = render_height(rd);
        render_frame_box(rd, box, &top, &bottom);
        if (pass) ENSURE(bottom == 0);
        for (int y = box[3]; y < H; y++) {
            for (int x = 0; x < W; x++) {
                const unsigned char *p = pixel(rd, x, y);
                ink[pass] += p[0] == 20 && p[1] == 20 && p[2] == 20;
                if (abs(p[0] - 68) > 8 || abs(p[1] - 1) > 8 || abs(p[2] - 84) > 8) continue;
                int k = x, monotone = 1, lum = -1;
                while (k + 1 < W) {
                    const unsigned char *q = pixel(rd, k + 1, y);
                    if ((q[0] == 20 && q[1] == 20 && q[2] == 20) || is_background(q)) break;
                    int l = 3 * q[0] + 6 * q[1] + q[2];
                    if (l + 6 < lum) monotone = 0;
                    lum = l > lum ? l : lum;
                    k++;
                }
                const unsigned char *e = pixel(rd, k, y);
                if (k - x >= 60 && monotone && abs(e[0] - 253) <= 8 && abs(e[1] - 231) <= 8 && abs(e[2] - 37) <= 8) found[pass]++;
            }
        }
        render_destroy(rd);
        m->nmuscles = nm;
    }
    sim_destroy(s);
    ENSURE(found[0] >= 4); /* several rows of the ramp */
    ENSURE(ink[0] > 100);  /* "activation 0 ... 1" */
    ENSURE(found[1] == 0 && ink[1] == 0);
    return 0;
}

/* render.draw.wraps, .points, .joints each add pixels; points and joints show even inside a
 * bone (drawn on top); drawing never changes the state */
static int test_draw_keys(void) {
    ElbowModel *m = shipped();
    if (!m) {
        printf("  (scenes/elbow.yaml not found: skipped)\n");
        return 0;
    }
    ElbowError err = {0};
    SimState *s = sim_create(m, &err);
    ENSURE(s != NULL);
    sim_set_coordinates(s, DEG2RAD(80), DEG2RAD(10), 0, 0);
    RenderDef def = test_def();
    def.distance = 0;
    Renderer *base = render_create(m, &def, &err);
    ENSURE(base != NULL);
    SimState before = *s;
    MuscleState *mbefore = malloc(sizeof *mbefore * (size_t)m->nmuscles);
    ENSURE(mbefore != NULL);
    memcpy(mbefore, s->muscle, sizeof *mbefore * (size_t)m->nmuscles);
    ENSURE(render_draw(base, m, s, &err) == 0);
    ENSURE(memcmp(&before, s, sizeof before) == 0);
    ENSURE(memcmp(mbefore, s->muscle, sizeof *mbefore * (size_t)m->nmuscles) == 0);
    free(mbefore);
    int W = render_width(base), H = render_height(base);
    for (int key = 0; key < 3; key++) {
        RenderDef on = def;
        if (key == 0) on.draw_wraps = 1;
        if (key == 1) on.draw_points = 1;
        if (key == 2) on.draw_joints = 1;
        Renderer *rd = render_create(m, &on, &err);
        ENSURE(rd != NULL);
        ENSURE(render_draw(rd, m, s, &err) == 0);
        ENSURE(memcmp(&before, s, sizeof before) == 0);
        long changed = 0;
        for (int y = 0; y < H; y++)
            for (int x = 0; x < W; x++) changed += memcmp(pixel(rd, x, y), pixel(base, x, y), 3) != 0;
        if (changed < 40) fprintf(stderr, "  draw key %d changed %ld pixels\n", key, changed);
        ENSURE(changed >= 40);
        if (key == 1) { /* the triceps' olecranon insertion and every other point: dark grey */
            int dark = 0, npts = 0;
            for (int i = 0; i < m->nmuscles; i++)
                for (int k = 0; k < m->muscles[i].npoints; k++) {
                    double w[3];
                    int x, y;
                    sim_point_world(s, m->muscles[i].points[k].body, m->muscles[i].points[k].point, w);
                    if (!pixel_of(rd, w, &x, &y)) continue;
                    const unsigned char *p = pixel(rd, x, y);
                    npts++;
                    dark += p[0] < 90 && p[1] < 90 && p[2] < 90 && abs(p[0] - p[2]) < 20;
                }
            ENSURE(npts > 10 && dark == npts);
        }
        if (key == 2) { /* the trochlea centre, inside the humerus: red */
            double w[3];
            int x, y;
            sim_point_world(s, m->elbow.humerus, m->elbow.trochlea, w);
            ENSURE(pixel_of(rd, w, &x, &y));
            const unsigned char *p = pixel(rd, x, y);
            if (!(p[0] > 60 && p[0] > 2 * p[1] && p[0] > 2 * p[2])) fprintf(stderr, "  trochlea pixel (%d, %d): %d %d %d\n", x, y, p[0], p[1], p[2]);
            ENSURE(p[0] > 60 && p[0] > 2 * p[1] && p[0] > 2 * p[2]);
        }
        render_destroy(rd);
    }
    render_destroy(base);
    sim_destroy(s);
    return 0;
}

/* frame_box_filter (the anti-aliasing resolve, frame_writer.h) against the box filter written
 * out plainly: every factor 1-5 (2 has its own SSE2 path, 3 and 4 constant-factor loops),
 * widths that leave a tail after the 4-pixel SSE2 steps, random bytes (every rounding case of
 * (sum + n/2) / n is hit); dst alpha is 255 whatever the source alpha; f = 1 also in place */
static int test_box_filter(void) {
    const int sizes[][2] = {{1, 1}, {3, 2}, {4, 3}, {7, 5}, {33, 9}, {64, 4}};
    unsigned seed = 12345;
    for (int f = 1; f <= 5; f++)
        for (size_t z = 0; z < sizeof sizes / sizeof sizes[0]; z++) {
            int w = sizes[z][0], h = sizes[z][1];
            size_t sw = (size_t)w * f, sh = (size_t)h * f;
            unsigned char *src = malloc(sw * sh * 4), *dst = malloc((size_t)w * h * 4), *want = malloc((size_t)w * h * 4);
            ENSURE(src && dst && want);
            for (size_t k = 0; k < sw * sh * 4; k++) {
                seed = seed * 1103515245u + 12345u;
                src[k] = (unsigned char)(seed >> 16);
            }
            if (z == 0) memset(src, 255, sw * sh * 4); /* the largest sums */
            for (int y = 0; y < h; y++)
                for (int x = 0; x < w; x++)
                    for (int c = 0; c < 4; c++) {
                        unsigned sum = 0;
                        for (int j = 0; j < f; j++)
                            for (int i = 0; i < f; i++) sum += src[(((size_t)y * f + j) * sw + (size_t)x * f + i) * 4 + c];
                        unsigned n = (unsigned)(f * f);
                        want[((size_t)y * w + x) * 4 + c] = c == 3 ? 255 : (unsigned char)((sum + n / 2) / n);
                    }
            memset(dst, 7, (size_t)w * h * 4);
            frame_box_filter(src, f, w, h, dst);
            size_t bad = 0;
            for (size_t k = 0; k < (size_t)w * h * 4; k++) bad += dst[k] != want[k];
            if (bad) fprintf(stderr, "  f %d, %dx%d: %zu bytes differ\n", f, w, h, bad);
            ENSURE(bad == 0);
            if (f == 1) { /* in place, as render.c calls it when GL draws into the frame */
                frame_box_filter(src, 1, w, h, src);
                ENSURE(memcmp(src, want, (size_t)w * h * 4) == 0);
            }
            free(src);
            free(dst);
            free(want);
        }
    return 0;
}


/* The default frame path draws into a framebuffer object and clears, reads back and
 * box-filters only the rectangle the arm can have drawn in this frame or the last (render.c
 * render_draw; ELBOW_RENDER_FBO=1 requires it). It must give the same bytes as drawing into
 * OSMesa's own buffer, cleared and filtered whole (ELBOW_RENDER_FBO=0), frame after frame while
 * the arm moves both ways (so that the rectangle grows and shrinks), with every draw key, the
 * load arrow and its moving label, antialias 1 and 2 (and 3 with a fixed camera), pose
 * framing and a non-white background. */
static int test_fbo_same_pixels(void) {
    static ElbowModel hold;
    ElbowError err = {0};
    if (access("scenes/hold_loads.yaml", R_OK) != 0) {
        printf("  (scenes/hold_loads.yaml not found: skipped)\n");
        return 0;
    }
    ENSURE(run_load_model("scenes/hold_loads.yaml", NULL, 0, &hold, &err) == 0);
    ENSURE(hold.nloads > 0);
    struct {
        int antialias, all_keys;
        Framing framing;
        double background[3];
    } cases[] = {{2, 0, FRAMING_POSE, {1, 1, 1}},
                 {1, 1, FRAMING_POSE, {0.3, 0.55, 0.123}},
                 {2, 1, FRAMING_POSE, {0.05, 0.05, 0.1}},
                 {3, 0, FRAMING_RANGE, {1, 1, 1}}};
    const char *was = getenv("ELBOW_RENDER_FBO");
    char saved[16] = "";
    if (was) snprintf(saved, sizeof saved, "%s", was);
    int frames = 0, same = 0;
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        RenderDef def = hold.render;
        def.width = 320;
        def.height = 240;
        def.antialias = cases[c].antialias;
        def.framing = cases[c].framing;
        v3_copy(def.background, cases[c].background);
        def.draw_muscles = def.draw_loads = def.draw_overlay = 1;
        def.draw_axes = def.draw_wraps = def.draw_points = def.draw_joints = cases[c].all_keys;
        setenv("ELBOW_RENDER_FBO", "0", 1);
        Renderer *whole = render_create(&hold, &def, &err);
        setenv("ELBOW_RENDER_FBO", "1", 1);
        Renderer *fbo = whole ? render_create(&hold, &def, &err) : NULL;
        if (!fbo) fprintf(stderr, "  %s\n", err.msg);
        ENSURE(whole && fbo);
        SimState *s = sim_create(&hold, &err);
        ENSURE(s != NULL);
        size_t n = (size_t)render_width(fbo) * (size_t)render_height(fbo) * 4;
        for (int f = 0; f < 16; f++) {
            /* up to 140 deg and back down, pronating, and the load swinging round */
            double flex = 140.0 * (f < 8 ? f / 7.0 : (15 - f) / 7.0), pro = -60.0 + 8.0 * f;
            sim_set_coordinates(s, DEG2RAD(flex), DEG2RAD(pro), 0, 0);
            double g[3] = {15.0 * sin(0.7 * f), -20.0 + 2.0 * f, 5.0};
            s->load_override[0] = 1; /* the force the arrow and its label show */
            v3_copy(s->load_override_force[0], g);
            ENSURE(render_draw(whole, &hold, s, &err) == 0);
            ENSURE(render_draw(fbo, &hold, s, &err) == 0);
            frames++;
            if (memcmp(render_pixels(whole), render_pixels(fbo), n) == 0) same++;
            else fprintf(stderr, "  case %zu frame %d: pixels differ\n", c, f);
        }
        sim_destroy(s);
        render_destroy(whole);
        render_destroy(fbo);
    }
    if (was) setenv("ELBOW_RENDER_FBO", saved, 1);
    else unsetenv("ELBOW_RENDER_FBO");
    model_free(&hold);
    printf("  %d of %d frames byte-identical (framebuffer object, partial clear/read/filter vs whole buffer)\n", same, frames);
    ENSURE(same == frames);
    return 0;
}

TEST_MAIN(test_box_filter, test_fbo_same_pixels, test_known_pose_pixels, test_flexion_moves_forearm_only, test_muscle_activation_colour,
          test_load_arrow, test_overlay, test_deterministic_frames, test_png, test_threaded_png, test_project,
          test_check_def, test_video, test_shipped_scene, test_framing, test_antialias, test_colorbar,
          test_draw_keys)
