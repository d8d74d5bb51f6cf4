/* PLplot figures: synthetic run and sweep CSVs in a mkdtemp folder, figures checked by
 * decoding them with libpng (size, not blank, line colours present), CSV errors with line
 * numbers, missing folders, no leftover .tmp files, byte-identical repeats. */
#include <dirent.h>
#include <math.h>
#include <png.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "output.h"
#include "plot.h"
#include "test.h"

#define PI_ 3.14159265358979323846

static char g_root[64];

static void cleanup_tmp(void) {
    if (g_root[0]) output_remove_tree(g_root);
}

/* a fresh folder <root>/<name> (root made once, removed at exit) */
static const char *fresh_dir(const char *name) {
    static char path[256];
    if (!g_root[0]) {
        strcpy(g_root, "/tmp/elbow_test_plot_XXXXXX");
        if (!mkdtemp(g_root)) {
            perror("mkdtemp");
            exit(1);
        }
        atexit(cleanup_tmp);
    }
    snprintf(path, sizeof path, "%s/%s", g_root, name);
    output_remove_tree(path);
    if (mkdir(path, 0777)) {
        perror(path);
        exit(1);
    }
    return path;
}

static int file_exists(const char *dir, const char *name) {
    char p[512];
    struct stat st;
    snprintf(p, sizeof p, "%s/%s", dir, name);
    return stat(p, &st) == 0;
}

/* number of entries in dir whose name starts with prefix */
static int count_prefix(const char *dir, const char *prefix) {
    DIR *d = opendir(dir);
    if (!d) return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d))) n += strncmp(e->d_name, prefix, strlen(prefix)) == 0;
    closedir(d);
    return n;
}

/* number of entries in dir whose name ends in .tmp */
static int count_tmp(const char *dir) {
    DIR *d = opendir(dir);
    if (!d) return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d))) {
        size_t l = strlen(e->d_name);
        if (l > 4 && strcmp(e->d_name + l - 4, ".tmp") == 0) n++;
    }
    closedir(d);
    return n;
}

/* ---- synthetic CSVs ---------------------------------------------------------------- */

#define NMUSCLE 2
static const char *const muscle_names[NMUSCLE] = {"alpha", "beta_two"};

/* output.c's header, with one load and (if muscles) two muscles */
static void write_header(FILE *f, int muscles) {
    fputs("time_s,flexion_deg,pronation_deg,flexion_rate_deg_s,pronation_rate_deg_s,"
          "forearm_elevation_deg,eq3_humeroradial_gap_m,eq4_humeroulnar_gap_m,"
          "eq5_radioulnar_gap_m,eq6_ulna_axial_rotation_rad,load_hand_fx_N,load_hand_fy_N,load_hand_fz_N",
          f);
    for (int m = 0; muscles && m < NMUSCLE; m++) {
        const char *n = muscle_names[m];
        fprintf(f, ",%s_tension_N,%s_length_m,%s_speed_m_s,%s_activation,%s_voltage_mV,"
                   "%s_moment_arm_flexion_m,%s_moment_arm_pronation_m",
                n, n, n, n, n, n, n);
    }
    fputs(",kinetic_energy_J,potential_energy_J,work_in_J,energy_balance_J\n", f);
}

/* rows of known sine curves over 5 s; spike_row >= 0 puts alpha's tension at 100 N there;
 * bad_line > 1 writes that file line with one field missing, bad_text a non-number */
static int write_run_csv(const char *dir, int nrows, int muscles, int spike_row, int bad_line, int text_line) {
    char path[512];
    snprintf(path, sizeof path, "%s/timeseries.csv", dir);
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    write_header(f, muscles);
    double dt = 5.0 / nrows;
    for (int i = 0; i < nrows; i++) {
        int line = i + 2;
        double t = i * dt, w = 2 * PI_ / 5.0;
        if (line == text_line)
            fprintf(f, "%.6f,%.9g,abc,0,0,%.9g", t, 90 - 40 * sin(w * t), -40 * sin(w * t));
        else
            fprintf(f, "%.6f,%.9g,%.9g,0,0,%.9g", t, 90 - 40 * sin(w * t), 20 * sin(2 * w * t), -40 * sin(w * t));
        fprintf(f, ",%.6g,%.6g,%.6g,0", 1e-6 * (1.5 + sin(w * t)), 1e-9 * (1.5 + cos(w * t)), -3e-8);
        if (line != bad_line) fprintf(f, ",0,0,-9.81");
        else fprintf(f, ",0,0");
        for (int m = 0; muscles && m < NMUSCLE; m++) {
            double T = m == 0 ? 10 + 8 * sin(w * t) : 5 + 4 * cos(w * t);
            if (m == 0 && i == spike_row) T = 100;
            double L = m == 0 ? 0.30 - 0.02 * sin(w * t) : 0.25 + 0.02 * sin(w * t);
            fprintf(f, ",%.9g,%.9g,0,0.5,-60,0.03,0", T, L);
        }
        fprintf(f, ",%.9g,%.9g,0,0\n", 0.1 * t, -0.2);
    }
    return fclose(f);
}

/* ---- PNG checks ------------------------------------------------------------------------ */

/* width and height from the IHDR chunk; 0 if the signature or chunk is wrong */
static int png_ihdr(const char *path, unsigned *w, unsigned *h) {
    static const unsigned char sig[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    unsigned char b[24];
    FILE *f = fopen(path, "rb");
    if (!f) return 0;
    size_t got = fread(b, 1, sizeof b, f);
    fclose(f);
    if (got != sizeof b || memcmp(b, sig, 8) || memcmp(b + 12, "IHDR", 4)) return 0;
    *w = (unsigned)b[16] << 24 | (unsigned)b[17] << 16 | (unsigned)b[18] << 8 | b[19];
    *h = (unsigned)b[20] << 24 | (unsigned)b[21] << 16 | (unsigned)b[22] << 8 | b[23];
    return 1;
}

typedef struct {
    unsigned char *rgb;
    int w, h;
} Image;

static int png_load(const char *path, Image *im) {
    png_image p;
    memset(&p, 0, sizeof p);
    p.version = PNG_IMAGE_VERSION;
    if (!png_image_begin_read_from_file(&p, path)) return -1;
    p.format = PNG_FORMAT_RGB;
    im->rgb = malloc(PNG_IMAGE_SIZE(p));
    if (!im->rgb || !png_image_finish_read(&p, NULL, im->rgb, 0, NULL)) {
        free(im->rgb);
        png_image_free(&p);
        return -1;
    }
    im->w = (int)p.width;
    im->h = (int)p.height;
    return 0;
}

static int near_rgb(const unsigned char *px, const int rgb[3]) {
    for (int k = 0; k < 3; k++)
        if (abs((int)px[k] - rgb[k]) > 12) return 0;
    return 1;
}

/* pixels of colour rgb inside the box [x0,x1) x [y0,y1) */
static long count_colour(const Image *im, const int rgb[3], int x0, int y0, int x1, int y1) {
    long n = 0;
    for (int y = y0; y < y1 && y < im->h; y++)
        for (int x = x0; x < x1 && x < im->w; x++) n += near_rgb(im->rgb + 3 * ((size_t)y * im->w + x), rgb);
    return n;
}

/* the figure exists, is a PNG of the documented size, mostly white but not blank, and
 * shows the colours of lines 0..ncolours-1 (more pixels than a legend sample alone) */
static int check_figure(const char *dir, const char *name, int ncolours) {
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    unsigned w = 0, h = 0;
    if (!png_ihdr(path, &w, &h)) {
        fprintf(stderr, "  %s: missing or not a PNG\n", path);
        return 1;
    }
    ENSURE(w == PLOT_WIDTH_PX);
    ENSURE(h == PLOT_HEIGHT_PX);
    Image im;
    ENSURE(png_load(path, &im) == 0);
    ENSURE(im.w == (int)w && im.h == (int)h);
    static const int white[3] = {255, 255, 255};
    long total = (long)im.w * im.h, nwhite = count_colour(&im, white, 0, 0, im.w, im.h), ndark = 0;
    for (long i = 0; i < total; i++) {
        const unsigned char *px = im.rgb + 3 * i;
        ndark += px[0] < 80 && px[1] < 80 && px[2] < 80;
    }
    printf("  %-18s %ux%u  white %.1f%%  dark %ld px", name, w, h, 100.0 * nwhite / total, ndark);
    int rc = 0;
    if (!(nwhite > total / 2)) rc = 1;    /* white background */
    if (!(total - nwhite > 5000)) rc = 1; /* something is drawn */
    if (!(ndark > 2500)) rc = 1;          /* black axes, ticks and text */
    for (int i = 0; i < ncolours; i++) {
        int rgb[3];
        plot_line_rgb(i, rgb);
        long n = count_colour(&im, rgb, 0, 0, im.w, im.h);
        printf("  line%d %ld px", i, n);
        if (!(n > 400)) rc = 1;
    }
    printf("\n");
    free(im.rgb);
    ENSURE(rc == 0);
    return 0;
}

static int same_bytes(const char *a, const char *b) {
    FILE *fa = fopen(a, "rb"), *fb = fopen(b, "rb");
    int same = fa && fb;
    while (same) {
        int ca = fgetc(fa), cb = fgetc(fb);
        if (ca != cb) same = 0;
        if (ca == EOF || cb == EOF) break;
    }
    if (fa) fclose(fa);
    if (fb) fclose(fb);
    return same;
}

/* ---- tests ------------------------------------------------------------------------------- */

static const char *const run_figures[6] = {"muscle_tension.png", "muscle_length.png", "forearm_angle.png",
                                           "joint_angles.png", "residuals.png", "summary.png"};

/* 6000 rows (decimated to 4000 points per line): all six figures, listed in order */
static int test_run_figures(void) {
    const char *dir = fresh_dir("run");
    ENSURE(write_run_csv(dir, 6000, 1, -1, 0, 0) == 0);
    ElbowError err = {0, ""};
    PlotFiles made;
    int rc = plot_run_files(dir, &made, &err);
    if (rc) fprintf(stderr, "  %s\n", err.msg);
    ENSURE(rc == 0);
    ENSURE(made.n == 6);
    for (int i = 0; i < 6; i++) ENSURE(strcmp(made.name[i], run_figures[i]) == 0);
    ENSURE(check_figure(dir, "muscle_tension.png", 2) == 0);
    ENSURE(check_figure(dir, "muscle_length.png", 2) == 0);
    ENSURE(check_figure(dir, "forearm_angle.png", 1) == 0);
    ENSURE(check_figure(dir, "joint_angles.png", 2) == 0);
    ENSURE(check_figure(dir, "residuals.png", 3) == 0);
    ENSURE(check_figure(dir, "summary.png", 2) == 0);
    ENSURE(count_tmp(dir) == 0);
    ENSURE(file_exists(dir, "timeseries.csv"));
    return 0;
}

/* same CSV, same folder name -> the same PNG bytes */
static int test_run_deterministic(void) {
    const char *a = fresh_dir("det_a");
    char adir[256], bdir[256];
    snprintf(adir, sizeof adir, "%s/run", a);
    ENSURE(mkdir(adir, 0777) == 0);
    const char *b = fresh_dir("det_b");
    snprintf(bdir, sizeof bdir, "%s/run", b);
    ENSURE(mkdir(bdir, 0777) == 0);
    ENSURE(write_run_csv(adir, 800, 1, -1, 0, 0) == 0);
    ENSURE(write_run_csv(bdir, 800, 1, -1, 0, 0) == 0);
    ElbowError err = {0, ""};
    ENSURE(plot_run(adir, &err) == 0);
    ENSURE(plot_run(bdir, &err) == 0);
    for (int i = 0; i < 5; i++) {
        char pa[512], pb[512];
        snprintf(pa, sizeof pa, "%s/%s", adir, run_figures[i]);
        snprintf(pb, sizeof pb, "%s/%s", bdir, run_figures[i]);
        ENSURE(same_bytes(pa, pb));
    }
    /* and a different CSV gives a different image */
    ENSURE(write_run_csv(bdir, 800, 1, 400, 0, 0) == 0);
    ENSURE(plot_run(bdir, &err) == 0);
    char pa[512], pb[512];
    snprintf(pa, sizeof pa, "%s/muscle_tension.png", adir);
    snprintf(pb, sizeof pb, "%s/muscle_tension.png", bdir);
    ENSURE(!same_bytes(pa, pb));
    return 0;
}

/* a one-row spike in 20000 rows survives the decimation: alpha's colour reaches the top
 * part of the plot area (the y range is 0..~105 N, the sines stay below 18 N) */
static int test_spike_survives_decimation(void) {
    const char *dir = fresh_dir("spike");
    ENSURE(write_run_csv(dir, 20000, 1, 12343, 0, 0) == 0);
    ElbowError err = {0, ""};
    ENSURE(plot_run(dir, &err) == 0);
    char path[512];
    snprintf(path, sizeof path, "%s/muscle_tension.png", dir);
    Image im;
    ENSURE(png_load(path, &im) == 0);
    int rgb[3];
    plot_line_rgb(0, rgb);
    /* plot area: x 0.10..0.71 of the width; top quarter of the panel (y from 9% down) */
    long top = count_colour(&im, rgb, 110, 70, 700, 70 + 150);
    long all = count_colour(&im, rgb, 110, 60, 700, 620);
    free(im.rgb);
    printf("  alpha pixels in the top of the plot: %ld of %ld\n", top, all);
    ENSURE(top > 50);
    ENSURE(all > 1000);
    return 0;
}

/* a run without muscles: the muscle figures are skipped, the others made */
static int test_run_without_muscles(void) {
    const char *dir = fresh_dir("bare");
    ENSURE(write_run_csv(dir, 300, 0, -1, 0, 0) == 0);
    ElbowError err = {0, ""};
    PlotFiles made;
    ENSURE(plot_run_files(dir, &made, &err) == 0);
    ENSURE(made.n == 3);
    ENSURE(!file_exists(dir, "muscle_tension.png"));
    ENSURE(!file_exists(dir, "muscle_length.png"));
    ENSURE(check_figure(dir, "forearm_angle.png", 1) == 0);
    ENSURE(check_figure(dir, "joint_angles.png", 2) == 0);
    ENSURE(check_figure(dir, "residuals.png", 3) == 0);
    ENSURE(!file_exists(dir, "summary.png")); /* a summary needs muscles */
    ENSURE(count_tmp(dir) == 0);
    return 0;
}

static int no_png(const char *dir) {
    for (int i = 0; i < 5; i++)
        if (file_exists(dir, run_figures[i])) return 0;
    return count_tmp(dir) == 0;
}

static int test_malformed_rows(void) {
    const char *dir = fresh_dir("bad");
    ElbowError err = {0, ""};
    /* wrong column count on file line 5 */
    ENSURE(write_run_csv(dir, 50, 1, -1, 5, 0) == 0);
    ENSURE(plot_run(dir, &err) == ELBOW_EXIT_OUTPUT);
    printf("  %s\n", err.msg);
    ENSURE(err.code == ELBOW_EXIT_OUTPUT);
    ENSURE(strstr(err.msg, "timeseries.csv:5:") != NULL);
    ENSURE(no_png(dir));
    /* a non-number on line 3, named by its column */
    ElbowError e2 = {0, ""};
    ENSURE(write_run_csv(dir, 50, 1, -1, 0, 3) == 0);
    ENSURE(plot_run(dir, &e2) == ELBOW_EXIT_OUTPUT);
    printf("  %s\n", e2.msg);
    ENSURE(strstr(e2.msg, "timeseries.csv:3:") != NULL);
    ENSURE(strstr(e2.msg, "pronation_deg") != NULL);
    ENSURE(no_png(dir));
    /* a header only */
    ElbowError e3 = {0, ""};
    ENSURE(write_run_csv(dir, 0, 1, -1, 0, 0) == 0);
    ENSURE(plot_run(dir, &e3) == ELBOW_EXIT_OUTPUT);
    printf("  %s\n", e3.msg);
    ENSURE(strstr(e3.msg, "no data rows") != NULL);
    ENSURE(no_png(dir));
    return 0;
}

static int test_malformed_header(void) {
    const char *dir = fresh_dir("badhdr");
    char path[512];
    snprintf(path, sizeof path, "%s/timeseries.csv", dir);
    const char *cases[][2] = {
        {"flexion_deg,time_s\n1,2\n", "time_s"},       /* time must come first */
        {"time_s,,flexion_deg\n1,2,3\n", "empty name"}, /* empty column name */
        {"time_s,a_deg,a_deg\n1,2,3\n", "duplicate"},   /* duplicate name */
        {"", "empty"},                                   /* empty file */
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        FILE *f = fopen(path, "w");
        ENSURE(f);
        fputs(cases[i][0], f);
        fclose(f);
        ElbowError err = {0, ""};
        ENSURE(plot_run(dir, &err) == ELBOW_EXIT_OUTPUT);
        printf("  %s\n", err.msg);
        ENSURE(strstr(err.msg, "timeseries.csv:1:") != NULL);
        ENSURE(strstr(err.msg, cases[i][1]) != NULL);
        ENSURE(no_png(dir));
    }
    return 0;
}

static int test_missing_folder_and_csv(void) {
    ElbowError err = {0, ""};
    ENSURE(plot_run("/nonexistent/elbow_run_folder", &err) == ELBOW_EXIT_OUTPUT);
    printf("  %s\n", err.msg);
    ENSURE(strstr(err.msg, "/nonexistent/elbow_run_folder") != NULL);
    const char *dir = fresh_dir("empty");
    ElbowError e2 = {0, ""};
    ENSURE(plot_run(dir, &e2) == ELBOW_EXIT_OUTPUT);
    printf("  %s\n", e2.msg);
    ENSURE(strstr(e2.msg, "timeseries.csv") != NULL);
    ElbowError e3 = {0, ""};
    ENSURE(plot_sweep(dir, &e3) == ELBOW_EXIT_OUTPUT);
    ENSURE(strstr(e3.msg, "sweep.csv") != NULL);
    ElbowError e4 = {0, ""};
    ENSURE(plot_run(NULL, &e4) == ELBOW_EXIT_OUTPUT);
    return 0;
}

/* a figure that cannot be put in place (its name is taken by a non-empty folder, which
 * stops root too) fails with a message; the figures before it stay complete, no PNG is
 * half-made, no temporary file or folder is left */
static int test_unwritable_figure(void) {
    const char *dir = fresh_dir("unwritable");
    ENSURE(write_run_csv(dir, 200, 1, -1, 0, 0) == 0);
    char blocker[512], inside[600];
    snprintf(blocker, sizeof blocker, "%s/forearm_angle.png", dir);
    ENSURE(mkdir(blocker, 0777) == 0);
    snprintf(inside, sizeof inside, "%s/keep", blocker);
    ENSURE(mkdir(inside, 0777) == 0);
    ElbowError err = {0, ""};
    PlotFiles made;
    ENSURE(plot_run_files(dir, &made, &err) == ELBOW_EXIT_OUTPUT);
    printf("  %s\n", err.msg);
    ENSURE(strstr(err.msg, "forearm_angle.png") != NULL);
    ENSURE(made.n == 2);
    ENSURE(check_figure(dir, "muscle_tension.png", 2) == 0);
    ENSURE(!file_exists(dir, "joint_angles.png"));
    ENSURE(rmdir(inside) == 0);
    ENSURE(rmdir(blocker) == 0);
    ENSURE(count_tmp(dir) == 0);
    ENSURE(count_prefix(dir, ".plot-") == 0);
    /* a read-only folder (meaningful when not running as root) */
    if (geteuid() != 0) {
        ENSURE(chmod(dir, 0555) == 0);
        ElbowError e2 = {0, ""};
        int rc = plot_run(dir, &e2);
        chmod(dir, 0777);
        ENSURE(rc == ELBOW_EXIT_OUTPUT);
        ENSURE(strstr(e2.msg, "cannot write") != NULL);
    }
    return 0;
}

static int write_text(const char *dir, const char *name, const char *text) {
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    fputs(text, f);
    return fclose(f);
}

static int test_sweep_figures(void) {
    const char *dir = fresh_dir("sweep");
    /* rows out of order: they are sorted by the swept value */
    ENSURE(write_text(dir, "sweep.csv",
                      "load_kg,settled_flexion_deg,settled_elevation_deg,alpha_tension_N,beta_two_tension_N,steps\n"
                      "2,74,-15,34,9,1000\n0,90,0,10,5,1000\n1,82,-7.5,22,6,1000\n3,66,-22.5,46,14,1000\n"
                      "5,50,-37.5,70,30,1000\n4,58,-30,58,21,1000\n") == 0);
    ElbowError err = {0, ""};
    PlotFiles made;
    int rc = plot_sweep_files(dir, &made, &err);
    if (rc) fprintf(stderr, "  %s\n", err.msg);
    ENSURE(rc == 0);
    ENSURE(made.n == 2);
    ENSURE(strcmp(made.name[0], "sweep_angle.png") == 0);
    ENSURE(strcmp(made.name[1], "sweep_tension.png") == 0);
    ENSURE(check_figure(dir, "sweep_angle.png", 2) == 0);
    ENSURE(check_figure(dir, "sweep_tension.png", 2) == 0);
    ENSURE(count_tmp(dir) == 0);

    /* no tension columns: only the angle figure */
    const char *d2 = fresh_dir("sweep_angles_only");
    ENSURE(write_text(d2, "sweep.csv", "amplitude_nA,settled_flexion_deg\n10,80\n20,70\n30,55\n") == 0);
    ENSURE(plot_sweep_files(d2, &made, &err) == 0);
    ENSURE(made.n == 1);
    ENSURE(check_figure(d2, "sweep_angle.png", 1) == 0);
    ENSURE(!file_exists(d2, "sweep_tension.png"));

    /* malformed: line 4 has an extra field */
    const char *d3 = fresh_dir("sweep_bad");
    ENSURE(write_text(d3, "sweep.csv", "load_kg,settled_flexion_deg\n0,90\n1,80\n2,70,1\n3,60\n") == 0);
    ElbowError e3 = {0, ""};
    ENSURE(plot_sweep(d3, &e3) == ELBOW_EXIT_OUTPUT);
    printf("  %s\n", e3.msg);
    ENSURE(strstr(e3.msg, "sweep.csv:4:") != NULL);
    ENSURE(!file_exists(d3, "sweep_angle.png"));
    ENSURE(count_tmp(d3) == 0);
    return 0;
}

/* the line colours are far apart (and so tell the lines apart) */
static int test_plot_line_colours_distinct(void) {
    for (int i = 0; i < 10; i++)
        for (int j = 0; j < i; j++) {
            int a[3], b[3];
            plot_line_rgb(i, a);
            plot_line_rgb(j, b);
            int d = abs(a[0] - b[0]) + abs(a[1] - b[1]) + abs(a[2] - b[2]);
            ENSURE(d > 60);
        }
    return 0;
}

/* dark pixels (< 160 in every channel: thin lines may fall between two pixel columns) in
 * column x, rows [y0, y1): the axes' vertical borders and the legend box's sides */
static int dark_column(const Image *im, int x, int y0, int y1) {
    int n = 0;
    for (int y = y0; y < y1 && y < im->h; y++) {
        const unsigned char *p = im->rgb + 3 * ((size_t)y * im->w + x);
        n += p[0] < 160 && p[1] < 160 && p[2] < 160;
    }
    return n;
}

/* horizontal gap [px] between the plot's right axis and the legend box's left side in the
 * upper part of the figure; -1 if either is not found */
static int legend_gap(const char *dir, const char *name, int y0, int y1) {
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    Image im;
    if (png_load(path, &im)) return -1;
    int axis = -1, legend = -1, most = (y1 - y0) / 2;
    for (int x = im.w / 2; x < im.w; x++) { /* the right border: the longest dark column */
        int n = dark_column(&im, x, y0, y1);
        if (n > most) most = n, axis = x;
    }
    for (int x = axis + 3; axis >= 0 && x < im.w && legend < 0; x++)
        if (dark_column(&im, x, 30, y1) >= 25) legend = x;
    free(im.rgb);
    if (axis < 0 || legend < 0) fprintf(stderr, "  %s: axis column %d, legend column %d\n", name, axis, legend);
    return axis >= 0 && legend >= 0 ? legend - axis : -1;
}

/* the legend sits just right of the axes, also with short names (it used to hug the right
 * edge of the figure, far from the data); the summary stacks tension, length change and
 * forearm angle on one time axis, names the muscles once, beside the tension panel */
static int test_legend_beside_axes(void) {
    const char *dir = fresh_dir("legend");
    ENSURE(write_run_csv(dir, 500, 1, -1, 0, 0) == 0);
    ElbowError err = {0, ""};
    ENSURE(plot_run(dir, &err) == 0);
    int g1 = legend_gap(dir, "muscle_tension.png", 120, 560), g2 = legend_gap(dir, "forearm_angle.png", 120, 560);
    int g3 = legend_gap(dir, "summary.png", 60, 150);
    printf("  legend gap: tension %d px, forearm %d px, summary %d px\n", g1, g2, g3);
    ENSURE(g1 > 0 && g1 <= 30);
    ENSURE(g2 > 0 && g2 <= 30);
    ENSURE(g3 > 0 && g3 <= 30);
    return 0;
}

/* past the 10 palette colours, lines repeat a colour with another line style: every (colour,
 * style) pair of the first 80 series is different, line i and i + 10 differ in style, the
 * first 10 are solid; a run with 12 muscles makes its figures (summary included) */
static int test_line_styles_past_palette(void) {
    for (int i = 0; i < 10; i++) ENSURE(plot_line_style(i) == 1);
    for (int i = 0; i < 70; i++) ENSURE(plot_line_style(i) != plot_line_style(i + 10));
    for (int i = 0; i < 80; i++)
        for (int j = 0; j < i; j++) {
            int a[3], b[3];
            plot_line_rgb(i, a);
            plot_line_rgb(j, b);
            int same_colour = a[0] == b[0] && a[1] == b[1] && a[2] == b[2];
            ENSURE(!(same_colour && plot_line_style(i) == plot_line_style(j)));
        }
    const char *dir = fresh_dir("twelve");
    char path[512];
    snprintf(path, sizeof path, "%s/timeseries.csv", dir);
    FILE *f = fopen(path, "w");
    ENSURE(f != NULL);
    fputs("time_s,forearm_elevation_deg", f);
    for (int m = 0; m < 12; m++) fprintf(f, ",m%02d_tension_N,m%02d_length_m", m, m);
    fputc('\n', f);
    for (int i = 0; i < 200; i++) {
        double t = 0.01 * i;
        fprintf(f, "%g,%g", t, 30 * sin(t));
        for (int m = 0; m < 12; m++) fprintf(f, ",%g,%g", m + sin(t + m), 0.2 + 0.01 * m * t);
        fputc('\n', f);
    }
    ENSURE(fclose(f) == 0);
    ElbowError err = {0, ""};
    PlotFiles made;
    int rc = plot_run_files(dir, &made, &err);
    if (rc) fprintf(stderr, "  %s\n", err.msg);
    ENSURE(rc == 0);
    ENSURE(file_exists(dir, "summary.png") && file_exists(dir, "muscle_tension.png"));
    ENSURE(check_figure(dir, "summary.png", 10) == 0);
    return 0;
}

TEST_MAIN(test_run_figures, test_run_deterministic, test_spike_survives_decimation, test_run_without_muscles,
          test_malformed_rows, test_malformed_header, test_missing_folder_and_csv, test_unwritable_figure,
          test_sweep_figures, test_plot_line_colours_distinct, test_legend_beside_axes, test_line_styles_past_palette)
