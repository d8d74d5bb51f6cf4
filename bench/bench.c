/* elbow_bench: performance of the elbow simulator (issue #6).
 *
 *   build/bench/elbow_bench [--quick] [--no-sweep] [--md FILE] [--only SECTION,...]
 *
 * Run from anywhere (scene paths are absolute, from ELBOW_SOURCE_DIR). Every timed case is
 * the median of several runs (7, --quick 5) after one unmeasured warm-up run. Scratch
 * files go to a fresh /tmp/elbow_bench.XXXXXX/ and are removed at the end. The table printed at the end
 * (markdown) is what bench/results.md records; --md also writes it to FILE.
 *
 * Cases (see bench/results.md for the method notes):
 *   stepping      bare skeleton, nine muscles linear-hill, nine muscles hill-flv
 *   csv           run_scene with write_output=1, record_every 1 (CSV at 1 kHz; then HDF5
 *                 only), and on stored rows: the former printf row, the CSV row, its text
 *                 alone, the HDF5 row to the file closed, and output_h5_row alone between
 *                 steps (the step loop's share; the HDF5 writer thread does the rest)
 *   render        640x480, 60 frames per simulated second (render_draw + render_write_png),
 *                 and render-only frame rates
 *   muscle share  sim_step's own per-stage profile (SimState.profile_on, sim.h), checked to
 *                 give the same trajectory as the unprofiled step, and cross-checked against
 *                 sim_step with 0 vs 9 muscles
 *   growth        9, 50, 200, 1000 muscles (cyclic copies, forces scaled by 9/N), and the
 *                 same with copies of one three-point path; linear fit
 *   start-up      scene parse, meshes + mass properties, sim_create, in process and as a
 *                 fresh `elbowsim check` process; a 1,000,000-triangle sphere as OBJ,
 *                 binary STL and binary PLY in fresh child processes (wall time, peak RSS)
 *   memory        peak RSS of a default-scene run without and with rendering (fresh child
 *                 processes, ru_maxrss from wait4)
 *   sweep         GNU parallel -j1 vs -j2 over --set overrides
 *
 * Child modes (used by the bench itself through /proc/self/exe):
 *   --child-startup FILE   load scenes/elbow.yaml with the hand mesh replaced by FILE
 *   --child-mesh FILE      mesh_load + mesh_check_solid + massprops_from_mesh of FILE
 *   --child-run none|csv|render   the default scene run (2 s simulated) */
#define _GNU_SOURCE
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/time.h>
#include <sys/utsname.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <ode/ode.h>

#include "mesh.h"
#include "massprops.h"
#include "model.h"
#include "model_meshes.h"
#include "output.h"
#include "output_hdf5.h"
#include "path.h"
#include "frame_writer.h"
#include "render.h"
#include "run.h"
#include "scene.h"
#include "sim.h"

#ifndef ELBOWSIM_EXE
#define ELBOWSIM_EXE "build/elbowsim"
#endif
#ifndef ELBOW_BENCH_BUILD_TYPE
#define ELBOW_BENCH_BUILD_TYPE "?"
#endif

#define SRC ELBOW_SOURCE_DIR
/* the scratch folder: mkdtemp /tmp/elbow_bench.XXXXXX at start (so that two benches at once do
 * not share it), removed at the end */
static char g_scratch[64] = "/tmp/elbow_bench.XXXXXX";
#define SCRATCH g_scratch

/* SCRATCH followed by suffix, in one of four rotating static buffers (for argument lists) */
static const char *scratch_path(const char *suffix) {
    static char buf[4][160];
    static int next;
    char *b = buf[next++ & 3];
    snprintf(b, sizeof buf[0], "%s%s", g_scratch, suffix);
    return b;
}
#define ELBOW_SCENE SRC "/scenes/elbow.yaml"
#define BARE_SCENE SRC "/tests/scenes/bare_model.yaml"
#define MAX_RUNS 16

/* ---------------------------------------------------------------- settings --- */

static int g_quick = 0;
static int g_runs = 7;          /* measured runs per case (median) */
static long g_steps = 20000;    /* steps per stepping run (20 s simulated at 1 ms) */
static char g_self[1024];       /* this executable */

/* ------------------------------------------------------------------ helpers --- */

static double now(void) { return run_now_seconds(); }

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double median(const double *v, int n) {
    double t[MAX_RUNS * 4];
    if (n <= 0) return NAN;
    memcpy(t, v, (size_t)n * sizeof *v);
    qsort(t, (size_t)n, sizeof *t, cmp_double);
    return n % 2 ? t[n / 2] : 0.5 * (t[n / 2 - 1] + t[n / 2]);
}

static double vmin(const double *v, int n) {
    double r = v[0];
    for (int i = 1; i < n; i++) r = fmin(r, v[i]);
    return r;
}
static double vmax(const double *v, int n) {
    double r = v[0];
    for (int i = 1; i < n; i++) r = fmax(r, v[i]);
    return r;
}

static void die(const char *what, const ElbowError *err) {
    fprintf(stderr, "elbow_bench: %s: %s\n", what, err ? err->msg : strerror(errno));
    exit(1);
}

static ElbowModel *load(const char *scene, const char *const *ov, int nov) {
    ElbowModel *m = calloc(1, sizeof *m);
    ElbowError err = {0, ""};
    if (!m) die("out of memory", NULL);
    if (run_load_model(scene, ov, nov, m, &err)) die(scene, &err);
    return m;
}

static void unload(ElbowModel *m) {
    if (!m) return;
    model_free(m);
    free(m);
}

static SimState *make_sim(const ElbowModel *m) {
    ElbowError err = {0, ""};
    SimState *s = sim_create(m, &err);
    if (!s) die("sim_create", &err);
    return s;
}

static void rm_rf(const char *dir) {
    char cmd[2048];
    if (strncmp(dir, SCRATCH, strlen(SCRATCH)) != 0) return; /* only our scratch tree */
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (system(cmd)) fprintf(stderr, "elbow_bench: warning: could not remove %s\n", dir);
}

/* at exit of the parent: the whole scratch folder, leftovers included */
static void remove_scratch(void) { rm_rf(g_scratch); }

/* ------------------------------------------------------------------ results --- */

typedef struct {
    char name[128];
    double value;
    char unit[32];
    char target[48];
    int met; /* 1 met, 0 missed, -1 no target */
} Row;

static Row g_rows[96];
static int g_nrows;
static char g_details[65536];
static size_t g_ndetails;

static void row(const char *name, double value, const char *unit, const char *target, int met) {
    if (g_nrows >= (int)(sizeof g_rows / sizeof g_rows[0])) return;
    Row *r = &g_rows[g_nrows++];
    snprintf(r->name, sizeof r->name, "%s", name);
    r->value = value;
    snprintf(r->unit, sizeof r->unit, "%s", unit);
    snprintf(r->target, sizeof r->target, "%s", target ? target : "");
    r->met = target ? met : -1;
    printf("  %-58s %12.4g %-14s %s%s\n", name, value, unit, target ? target : "",
           target ? (met ? "  MET" : "  MISSED") : "");
    fflush(stdout);
}

static void detail(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static void detail(const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    char line[1024];
    vsnprintf(line, sizeof line, fmt, ap);
    va_end(ap);
    printf("    %s\n", line);
    fflush(stdout);
    if (g_ndetails + strlen(line) + 8 < sizeof g_details)
        g_ndetails += (size_t)snprintf(g_details + g_ndetails, sizeof g_details - g_ndetails, "- %s\n", line);
}

static void section(const char *title) {
    printf("\n== %s\n", title);
    fflush(stdout);
}

/* ------------------------------------------------------------------ machine --- */

static void cpu_model(char *out, size_t n) {
    snprintf(out, n, "unknown");
    FILE *f = fopen("/proc/cpuinfo", "r");
    if (!f) return;
    char line[512];
    while (fgets(line, sizeof line, f)) {
        if (strncmp(line, "model name", 10) == 0) {
            char *c = strchr(line, ':');
            if (c) {
                c++;
                while (*c == ' ' || *c == '\t') c++;
                c[strcspn(c, "\n")] = 0;
                snprintf(out, n, "%s", c);
            }
            break;
        }
    }
    fclose(f);
}

static char g_machine[1024];

static void machine_info(void) {
    char cpu[256];
    cpu_model(cpu, sizeof cpu);
    struct utsname u;
    uname(&u);
    time_t t = time(NULL);
    char date[64];
    strftime(date, sizeof date, "%Y-%m-%d %H:%M %Z", localtime(&t));
    snprintf(g_machine, sizeof g_machine,
             "date %s; CPU %s; %ld online cores (sysconf); %s %s %s; ODE %s (double), assimp %s; "
             "gcc %s, CMAKE_BUILD_TYPE %s; mode %s (%d runs per case, median)",
             date, cpu, sysconf(_SC_NPROCESSORS_ONLN), u.sysname, u.release, u.machine, ELBOW_ODE_VERSION,
             ELBOW_ASSIMP_VERSION, __VERSION__, ELBOW_BENCH_BUILD_TYPE, g_quick ? "--quick" : "full", g_runs);
    printf("elbow_bench: %s\n", g_machine);
}

/* ------------------------------------------------------------- child runs --- */

/* runs argv as a child, captures up to outsz-1 bytes of its stdout, returns its exit status;
 * *ru gets its resource usage (ru_maxrss = peak RSS in KiB), *wall its wall time */
static int run_child(char *const argv[], char *out, size_t outsz, struct rusage *ru, double *wall) {
    int fd[2];
    if (pipe(fd)) die("pipe", NULL);
    double t0 = now();
    pid_t pid = fork();
    if (pid < 0) die("fork", NULL);
    if (pid == 0) {
        close(fd[0]);
        dup2(fd[1], STDOUT_FILENO);
        close(fd[1]);
        execv(argv[0], argv);
        _exit(127);
    }
    close(fd[1]);
    size_t n = 0;
    ssize_t k;
    char sink[4096];
    while ((k = read(fd[0], n + 1 < outsz ? out + n : sink, n + 1 < outsz ? outsz - 1 - n : sizeof sink)) > 0)
        if (n + 1 < outsz) n += (size_t)k;
    close(fd[0]);
    if (outsz) out[n < outsz ? n : outsz - 1] = 0;
    int status = 0;
    struct rusage r;
    memset(&r, 0, sizeof r);
    if (wait4(pid, &status, 0, &r) < 0) die("wait4", NULL);
    *wall = now() - t0;
    if (ru) *ru = r;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}

/* ------------------------------------------------------------- stepping --- */

typedef struct {
    double rate[MAX_RUNS]; /* steps per wall second */
    int n;
    int fault;
    double final_flexion;
} StepRuns;

/* fresh state per run, nsteps sim_step calls timed */
static StepRuns time_stepping(const ElbowModel *m, long nsteps) {
    StepRuns r;
    memset(&r, 0, sizeof r);
    for (int run = -1; run < g_runs; run++) {
        SimState *s = make_sim(m);
        long n = run < 0 ? nsteps / 5 + 1 : nsteps;
        double t0 = now();
        for (long k = 0; k < n; k++)
            if (sim_step(s)) {
                r.fault = 1;
                break;
            }
        double t = now() - t0;
        if (run >= 0) r.rate[r.n++] = (double)n / t;
        r.final_flexion = s->flexion;
        sim_destroy(s);
    }
    return r;
}

static void report_stepping(const char *name, const ElbowModel *m, long nsteps, const char *target,
                            double target_value, double *median_out) {
    StepRuns r = time_stepping(m, nsteps);
    double med = median(r.rate, r.n), dt = m->experiment.timestep;
    char nm[160];
    snprintf(nm, sizeof nm, "%s: steps/s", name);
    row(nm, med, "steps/s", target, target ? med >= target_value : 0);
    snprintf(nm, sizeof nm, "%s: simulated s per wall s", name);
    row(nm, med * dt, "x real time", NULL, 0);
    detail("%s: %d muscles, dt %g s, %ld steps per run; runs %.0f..%.0f steps/s (%.2f us/step)%s", name,
           m->nmuscles, dt, nsteps, vmin(r.rate, r.n), vmax(r.rate, r.n), 1e6 / med,
           r.fault ? "; SIMULATION FAULT (numbers invalid)" : "");
    if (median_out) *median_out = med;
}

static void bench_stepping(double *full_rate) {
    section("stepping (sim_step, no output)");
    ElbowModel *bare = load(BARE_SCENE, NULL, 0);
    report_stepping("bare two-DOF skeleton (bare_model.yaml)", bare, g_steps, NULL, 0, NULL);
    unload(bare);
    ElbowModel *m = load(ELBOW_SCENE, NULL, 0);
    report_stepping("nine muscles, linear-hill, dt 1 ms (elbow.yaml)", m, g_steps, ">= 300000 steps/s", 300000,
                    full_rate);
    unload(m);
    const char *ov[] = {"model.muscle_defaults.law=hill-flv"};
    m = load(ELBOW_SCENE, ov, 1);
    report_stepping("nine muscles, hill-flv, dt 1 ms", m, g_steps, NULL, 0, NULL);
    unload(m);
}

/* ---------------------------------------------------------------- tables --- */

/* a load table of `rows` rows over the whole run on the bare skeleton: the step's cost
 * must not grow with the table's length (sim.c table_at bisects) */
static void bench_tables(void) {
    section("load table length (bare skeleton + one table load, sim_step)");
    const int sizes[] = {2, 1000, 200000};
    double rate[3];
    for (int k = 0; k < 3; k++) {
        ElbowModel *m = load(BARE_SCENE, NULL, 0);
        int n = sizes[k];
        LoadDef *l = &m->loads[0];
        memset(l, 0, sizeof *l);
        snprintf(l->name, sizeof l->name, "table%d", n);
        l->body = model_find_body(m, "hand");
        if (l->body < 0) l->body = m->nbodies - 1;
        l->point[1] = -0.3;
        l->profile = LOAD_TABLE;
        l->start = 0;
        l->end = INFINITY;
        l->ntable = n;
        l->table = malloc((size_t)n * 4 * sizeof *l->table);
        if (!l->table) die("out of memory", NULL);
        double span = (double)g_steps * m->experiment.timestep;
        for (int r = 0; r < n; r++) {
            double *row = &l->table[4 * (size_t)r];
            row[0] = span * r / (n - 1);
            row[1] = 0;
            row[2] = -5.0 - 5.0 * ((r % 7) / 7.0);
            row[3] = 0;
        }
        m->nloads = 1;
        char nm[96];
        snprintf(nm, sizeof nm, "table load, %d rows", n);
        report_stepping(nm, m, g_steps, NULL, 0, &rate[k]);
        unload(m);
    }
    row("step rate, 200000-row table / 2-row table", rate[2] / rate[0], "ratio", "~1 (O(log n) lookup)",
        rate[2] / rate[0] > 0.8);
}

/* ------------------------------------------------------------------- csv --- */

static void bench_csv(double nocsv_rate) {
    section("CSV output at 1 kHz");
    double dur = (double)g_steps * 0.001;
    char dset[64];
    snprintf(dset, sizeof dset, "experiment.duration=%g", dur);
    char root_out[200];
    snprintf(root_out, sizeof root_out, "output.root=%s/out", SCRATCH);
    const char *ov[] = {root_out, "output.name=csv", "output.record_every=1", dset};
    double rate[MAX_RUNS];
    int n = 0;
    long rows = 0;
    for (int run = -1; run < g_runs; run++) {
        RunOptions o;
        memset(&o, 0, sizeof o);
        o.scene_path = ELBOW_SCENE;
        o.overrides = ov;
        o.noverrides = 4;
        o.force = 1;
        o.quiet = 1;
        o.write_output = 1;
        RunResult res;
        ElbowError err = {0, ""};
        if (run_scene(&o, &res, &err)) die("run_scene (csv)", &err);
        if (run >= 0) rate[n++] = (double)res.steps / res.wall_seconds;
        rows = res.steps + 1;
    }
    double med = median(rate, n);
    row("nine muscles + CSV every step (run_scene): steps/s", med, "steps/s", NULL, 0);
    row("nine muscles + CSV every step: simulated s per wall s", med * 0.001, "x real time", NULL, 0);
    struct stat st;
    char csv[512];
    snprintf(csv, sizeof csv, "%s/out/csv/timeseries.csv", SCRATCH);
    long bytes = stat(csv, &st) == 0 ? (long)st.st_size : -1;
    detail("CSV run: %ld rows, %ld bytes (%.0f bytes/row); %.2f us/step vs %.2f without output -> %.2f us per row "
           "(%.0f%% of the step)",
           rows, bytes, bytes > 0 ? (double)bytes / (double)rows : 0.0, 1e6 / med, 1e6 / nocsv_rate,
           1e6 / med - 1e6 / nocsv_rate, 100.0 * (1.0 / med - 1.0 / nocsv_rate) * med);
    /* the same run writing timeseries.h5 only: the step loop copies each row, the HDF5 writer
     * thread makes and writes the chunks meanwhile */
    const char *ovh[] = {root_out, "output.name=h5", "output.record_every=1", dset,
                         "output.format=[hdf5]"};
    double rate_h5[MAX_RUNS];
    int nh = 0;
    for (int run = -1; run < g_runs; run++) {
        RunOptions o;
        memset(&o, 0, sizeof o);
        o.scene_path = ELBOW_SCENE;
        o.overrides = ovh;
        o.noverrides = 5;
        o.force = 1;
        o.quiet = 1;
        o.write_output = 1;
        RunResult res;
        ElbowError err = {0, ""};
        if (run_scene(&o, &res, &err)) die("run_scene (hdf5)", &err);
        if (run >= 0) rate_h5[nh++] = (double)res.steps / res.wall_seconds;
    }
    double med_h5 = median(rate_h5, nh);
    row("nine muscles + HDF5 every step (run_scene, format [hdf5]): steps/s", med_h5, "steps/s", NULL, 0);
    double csv_row_us = 1e6 / med - 1e6 / nocsv_rate, h5_row_us = 1e6 / med_h5 - 1e6 / nocsv_rate;
    row("a run's cost of a row: CSV / HDF5 (step time with the row less without output)",
        h5_row_us > 0 ? csv_row_us / h5_row_us : 0, "x", ">= 10x", h5_row_us > 0 && csv_row_us / h5_row_us >= 10);
    detail("HDF5 run: %.2f us/step vs %.2f without output -> %.2f us per row; the CSV run's row %.2f us",
           1e6 / med_h5, 1e6 / nocsv_rate, h5_row_us, csv_row_us);
    /* output_row alone, on a fixed state: the CSV (shortest round-trip numbers), the HDF5 file,
     * and the former printf row (%.9g / %.6g / %.6f per column, as output.c wrote it before
     * issue 16) as the baseline, measured in turn in every round so that load hits all alike.
     * A write is timed to the file closed (the HDF5 chunks compressed and written). */
    ElbowModel *m = load(ELBOW_SCENE, ov, 4);
    SimState *s = make_sim(m);
    enum { W_PRINTF, W_CSV, W_HDF5, W_TEXT, W_H5STEP, W_COUNT };
    static const char *const wname[W_COUNT] = {"former printf CSV row", "CSV row (shortest round-trip)", "HDF5 row",
                                               "CSV row's text alone (output_format_row, no stdio)",
                                               "HDF5 row between steps, output_h5_row alone"};
    double per[W_COUNT][MAX_RUNS];
    long wbytes[W_COUNT] = {0};
    long text_bytes = 0; /* W_TEXT: the rows' bytes, counted (and so not optimised away) */
    /* the cost of a now() pair, taken off each timed output_h5_row of W_H5STEP */
    double clock_pair = 1e9;
    for (int k = 0; k < 1000; k++) {
        double a = now(), b = now();
        if (b - a < clock_pair) clock_pair = b - a;
    }
    n = 0;
    long nrows = g_quick ? 5000 : 20000;
    int ncols = output_columns(m, NULL, 0);
    OutputColumn *cols = calloc((size_t)ncols, sizeof *cols);
    output_columns(m, cols, ncols);
    const char **fmt = calloc((size_t)ncols, sizeof *fmt);
    for (int c = 0; c < ncols; c++) {
        const char *nm = cols[c].name;
        size_t l = strlen(nm);
        int six = cols[c].group == OUTPUT_GROUP_RESIDUALS || !strcmp(nm, "humeroradial_share");
        static const char *const sfx[] = {"_activation", "_voltage_mV", "_moment_arm_flexion_m", "_moment_arm_pronation_m"};
        for (int k = 0; k < 4; k++)
            if (l > strlen(sfx[k]) && !strcmp(nm + l - strlen(sfx[k]), sfx[k])) six = 1;
        fmt[c] = c == 0 ? "%.6f" : six ? "%.6g" : "%.9g";
    }
    /* the rows of a real trajectory (compression depends on the data): nrows steps of the scene */
    double *traj = malloc((size_t)nrows * (size_t)ncols * sizeof *traj);
    if (!traj) die("out of memory", NULL);
    for (long k = 0; k < nrows; k++) {
        sim_step(s);
        output_row_values(s, traj + k * ncols);
    }
    for (int run = -1; run < g_runs; run++) {
        for (int w = 0; w < W_COUNT; w++) {
            RunOutput out;
            ElbowError err = {0, ""};
            snprintf(m->output.name, sizeof m->output.name, "rows%d", w);
            m->output.formats = 1u << (w == W_HDF5 || w == W_H5STEP ? OUTPUT_FORMAT_HDF5 : OUTPUT_FORMAT_CSV);
            double in_rows = 0; /* W_H5STEP: the time inside output_h5_row only */
            if (output_open(&out, m, 1, &err)) die("output_open", &err);
            double t0 = now();
            /* output_row's writing part, on the stored rows */
            for (long k = 0; k < nrows; k++) {
                const double *v = traj + k * ncols;
                if (w == W_PRINTF) {
                    for (int c = 0; c < ncols; c++) {
                        if (c) fputc(',', out.csv);
                        fprintf(out.csv, fmt[c], v[c]);
                    }
                    fputc('\n', out.csv);
                } else if (w == W_CSV) {
                    fwrite(out.line, 1, output_format_row(v, ncols, out.line), out.csv);
                } else if (w == W_TEXT) {
                    text_bytes += (long)output_format_row(v, ncols, out.line);
                } else if (w == W_H5STEP) {
                    /* a step between rows, as in a run: the writer thread works meanwhile */
                    sim_step(s);
                    double r0 = now();
                    output_h5_row(out.h5, v);
                    in_rows += now() - r0 - clock_pair;
                } else {
                    output_h5_row(out.h5, v);
                }
            }
            if (output_close_csv(&out, &err)) die("output_close_csv", &err);
            double t = now() - t0;
            if (run >= 0) per[w][n] = (w == W_H5STEP ? in_rows : t) / (double)nrows;
            char path[2048];
            struct stat fst;
            snprintf(path, sizeof path, "%s/timeseries.%s", out.folder.tmp_dir, w == W_HDF5 || w == W_H5STEP ? "h5" : "csv");
            wbytes[w] = w == W_TEXT ? text_bytes / (run + 2) : stat(path, &fst) == 0 ? (long)fst.st_size : -1;
            output_abort(&out);
        }
        if (run >= 0) n++;
    }
    m->output.formats = 1u << OUTPUT_FORMAT_CSV;
    char label[128];
    for (int w = 0; w < W_COUNT; w++) {
        snprintf(label, sizeof label, "writing a row: %s (9 muscles, %d numbers)", wname[w], ncols);
        row(label, 1e6 * median(per[w], n), "us/row", w == W_CSV ? "<= 1.5 us" : NULL,
            w == W_CSV && 1e6 * median(per[w], n) <= 1.5);
        detail("%s: %ld rows, %ld bytes (%.1f bytes/row); runs %.3f..%.3f us/row", wname[w], nrows, wbytes[w],
               (double)wbytes[w] / (double)nrows, 1e6 * vmin(per[w], n), 1e6 * vmax(per[w], n));
    }
    double sp_csv = median(per[W_PRINTF], n) / median(per[W_CSV], n);
    double sp_h5 = median(per[W_PRINTF], n) / median(per[W_HDF5], n);
    row("CSV row speed-up over the former printf row", sp_csv, "x", NULL, 0);
    row("HDF5 row speed-up over the former printf CSV row", sp_h5, "x", ">= 10x", sp_h5 >= 10);
    row("HDF5 row speed-up over the new CSV row", median(per[W_CSV], n) / median(per[W_HDF5], n), "x", ">= 10x",
        median(per[W_CSV], n) / median(per[W_HDF5], n) >= 10);
    row("HDF5 row between steps: speed-up over the new CSV row", median(per[W_CSV], n) / median(per[W_H5STEP], n), "x",
        ">= 10x", median(per[W_CSV], n) / median(per[W_H5STEP], n) >= 10);
    detail("the CSV row's stdio part (fwrite of the row into the 1 MB stream buffer, its flushes, the file's close): "
           "%.3f us/row of %.3f", 1e6 * (median(per[W_CSV], n) - median(per[W_TEXT], n)), 1e6 * median(per[W_CSV], n));
    free(cols);
    free(fmt);
    free(traj);
    sim_destroy(s);
    unload(m);
    rm_rf(scratch_path("/out"));
}

/* ---------------------------------------------------------------- render --- */

static void bench_render(void) {
    section("rendering 640x480");
    ElbowModel *m = load(ELBOW_SCENE, NULL, 0);
    RenderDef rd = m->render;
    rd.enabled = 1;
    rd.width = 640;
    rd.height = 480;
    rd.fps = 60;
    ElbowError err = {0, ""};
    /* llvmpipe's threads as `elbowsim run --frames` sets them (before the first context) */
    int lp_threads = run_set_render_threads(RUN_FRAME_THREADS);
    double t0 = now();
    Renderer *r = render_create(m, &rd, &err);
    double t_create = now() - t0;
    if (!r) die("render_create", &err);
    mkdir(scratch_path("/frames"), 0777);
    char path[256];
    /* simulation with a frame every 1/60 s of simulated time */
    long nsteps = g_quick ? 250 : 1000;
    double rate[MAX_RUNS];
    int n = 0;
    long frames = 0;
    for (int run = -1; run < g_runs; run++) {
        SimState *s = make_sim(m);
        const double dt = m->experiment.timestep;
        long frame = 0;
        double ts = now();
        for (long k = 0; k <= nsteps; k++) {
            while (s->time + 0.5 * dt >= (double)frame / rd.fps) {
                snprintf(path, sizeof path, "%s/frames/frame_%06ld.png", SCRATCH, frame + 1);
                unlink(path); /* frames are new files only (O_EXCL): the previous run's go first */
                if (render_draw(r, m, s, &err) || render_write_png(r, path, &err)) die("render", &err);
                frame++;
            }
            if (k == nsteps) break;
            if (sim_step(s)) die("sim_step fault while rendering", NULL);
        }
        double t = now() - ts;
        if (run >= 0) rate[n++] = (double)nsteps / t;
        frames = frame;
        sim_destroy(s);
    }
    double med = median(rate, n);
    row("nine muscles + 640x480 PNG at 60 fps sim time: steps/s", med, "steps/s", NULL, 0);
    row("nine muscles + 640x480 PNG at 60 fps: simulated s per wall s", med * 0.001, "x real time", NULL, 0);
    detail("render case: %ld steps and %ld frames per run; render_create %.1f ms (once)", nsteps, frames,
           1e3 * t_create);
    /* render-only frame rates on a fixed state. Each round measures every case in turn
     * (so that the machine's load moves them together): drawing alone; drawing + PNG in this
     * thread; drawing + PNG on the writer's threads, as `elbowsim run --frames` writes them
     * (the frames/s written, to the last file closed); the same at render.antialias 1; and,
     * with ffmpeg on PATH, drawing + the raw pipe to ffmpeg (`--video` alone) and both
     * (`--frames --video`), to the finished frames.mp4. */
    SimState *s = make_sim(m);
    for (int k = 0; k < 200; k++) sim_step(s);
    int nf = g_quick ? 40 : 120, nfv = g_quick ? 60 : 180;
    RenderDef rd1 = rd;
    rd1.antialias = 1;
    Renderer *r1 = render_create(m, &rd1, &err);
    if (!r1) die("render_create (antialias 1)", &err);
    char ffmpeg[4096];
    int have_ffmpeg = render_video_ffmpeg(ffmpeg, sizeof ffmpeg);
    double fps_draw[MAX_RUNS], fps_png[MAX_RUNS], png_ms[MAX_RUNS], fps_thr[MAX_RUNS], fps_draw1[MAX_RUNS],
        fps_thr1[MAX_RUNS], fps_vid[MAX_RUNS], fps_both[MAX_RUNS];
    n = 0;
    FrameWriter *fw = frame_writer_create(render_width(r), render_height(r), RUN_FRAME_THREADS, 2 * RUN_FRAME_THREADS, &err);
    if (!fw) die("frame_writer_create", &err);
    for (int run = -1; run < g_runs; run++) {
        double ta = now();
        for (int f = 0; f < nf; f++)
            if (render_draw(r, m, s, &err)) die("render_draw", &err);
        double tdraw = now() - ta;
        ta = now();
        for (int f = 0; f < nf; f++) {
            snprintf(path, sizeof path, "%s/frames/only_%06d.png", SCRATCH, f);
            unlink(path);
            if (render_draw(r, m, s, &err) || render_write_png(r, path, &err)) die("render", &err);
        }
        double tboth = now() - ta;
        /* as run.c writes them: drawn here, encoded and written by the writer's threads, to
         * the last file written */
        double tthr[2];
        for (int aa = 0; aa < 2; aa++) {
            Renderer *ra = aa ? r1 : r;
            ta = now();
            for (int f = 0; f < nf; f++) {
                snprintf(path, sizeof path, "%s/frames/thr%d_%d_%06d.png", SCRATCH, aa, run + 1, f);
                unlink(path);
                if (render_draw(ra, m, s, &err) || frame_writer_submit(fw, render_pixels(ra), path)) die("render (threads)", &err);
            }
            if (frame_writer_finish(fw, &err)) die("frame_writer_finish", &err);
            tthr[aa] = now() - ta;
        }
        ta = now();
        for (int f = 0; f < nf; f++)
            if (render_draw(r1, m, s, &err)) die("render_draw (antialias 1)", &err);
        double tdraw1 = now() - ta;
        double tvid[2] = {0, 0};
        for (int png = 0; have_ffmpeg && png < 2; png++) {
            ta = now();
            snprintf(path, sizeof path, "%s/frames/video_%d.mp4", SCRATCH, png);
            unlink(path);
            VideoPipe *vp = render_video_open(render_width(r), render_height(r), rd.fps, path, &err);
            if (!vp) die("render_video_open", &err);
            for (int f = 0; f < nfv; f++) {
                char pp[256];
                snprintf(pp, sizeof pp, "%s/frames/vid_%d_%06d.png", SCRATCH, run + 1, f);
                if (png) unlink(pp);
                if (render_draw(r, m, s, &err)) die("render_draw (video)", &err);
                if (png && frame_writer_submit(fw, render_pixels(r), pp)) die("render (video + png)", &err);
                if (render_video_write(vp, render_pixels(r))) die("render_video_write", NULL);
            }
            if (png && frame_writer_finish(fw, &err)) die("frame_writer_finish", &err);
            if (render_video_finish(vp, &err)) die("render_video_finish", &err);
            tvid[png] = now() - ta;
        }
        if (run >= 0) {
            fps_thr[n] = nf / tthr[0];
            fps_thr1[n] = nf / tthr[1];
            fps_draw[n] = nf / tdraw;
            fps_draw1[n] = nf / tdraw1;
            fps_png[n] = nf / tboth;
            png_ms[n] = 1e3 * (tboth - tdraw) / nf;
            fps_vid[n] = have_ffmpeg ? nfv / tvid[0] : 0;
            fps_both[n] = have_ffmpeg ? nfv / tvid[1] : 0;
            n++;
        }
    }
    row("render_draw alone, 640x480", median(fps_draw, n), "frames/s", NULL, 0);
    row("render_draw + render_write_png, 640x480", median(fps_png, n), "frames/s", NULL, 0);
    row("render_draw + PNG on the writer's threads (run.c), 640x480", median(fps_thr, n), "frames/s",
        ">= 300 frames/s", median(fps_thr, n) >= 300);
    row("render_draw alone, 640x480, antialias 1", median(fps_draw1, n), "frames/s", NULL, 0);
    row("render_draw + PNG on the writer's threads, 640x480, antialias 1", median(fps_thr1, n), "frames/s",
        ">= 300 frames/s", median(fps_thr1, n) >= 300);
    if (have_ffmpeg) {
        row("render_draw + raw frames piped to ffmpeg (--video), 640x480", median(fps_vid, n), "frames/s", NULL, 0);
        row("render_draw + PNG threads + ffmpeg pipe (--frames --video), 640x480", median(fps_both, n), "frames/s", NULL, 0);
    } else {
        detail("ffmpeg is not on PATH: no video rows");
    }
    detail("PNG writer: %d threads, %d slots, zlib level %d, no row filter", RUN_FRAME_THREADS,
           2 * RUN_FRAME_THREADS, FRAME_PNG_ZLIB_LEVEL);
    frame_writer_destroy(fw);
    char lp[64] = "Mesa's default (one per core)";
    if (lp_threads >= 0) snprintf(lp, sizeof lp, "LP_NUM_THREADS=%d (0: the drawing thread rasterises)", lp_threads);
    detail("render-only: %d frames per run (video %d, to the finished frames.mp4); PNG encode+write %.2f ms/frame; "
           "llvmpipe threads: %s",
           nf, nfv, median(png_ms, n), lp);
    render_destroy(r1);
    sim_destroy(s);
    render_destroy(r);
    unload(m);
    rm_rf(scratch_path("/frames"));
}

/* ---------------------------------------------------------- muscle share --- */

static double clock_cost_seconds(void) {
    const int n = 1000000;
    double t0 = now(), x = 0;
    for (int i = 0; i < n; i++) x += now();
    double t = now() - t0;
    if (x < 0) printf("?");
    return t / n;
}

typedef struct {
    double us[SIM_STAGE_COUNT]; /* median per-step microseconds of each stage (sim.h SimStage) */
    double muscle_us;           /* geometry + laws + apply: the muscle module */
    double total_us;            /* the sum of the stages */
} Breakdown;

/* sim_step's own profile (SimState.profile_on): the median over runs of each stage's time per
 * step, less one clock read per stage */
static Breakdown measure_breakdown(const ElbowModel *m, long nsteps, double clock_cost) {
    double per[SIM_STAGE_COUNT][MAX_RUNS];
    int n = 0;
    for (int run = -1; run < g_runs; run++) {
        SimState *s = make_sim(m);
        s->profile_on = 1;
        long ns = run < 0 ? nsteps / 5 + 1 : nsteps;
        for (long k = 0; k < ns && !s->fault; k++) sim_step(s);
        if (run >= 0) {
            for (int j = 0; j < SIM_STAGE_COUNT; j++) {
                long c = s->profile.count[j] > 0 ? s->profile.count[j] : 1;
                per[j][n] = 1e6 * (s->profile.seconds[j] / (double)c - clock_cost);
            }
            n++;
        }
        sim_destroy(s);
    }
    Breakdown b;
    b.total_us = 0;
    for (int j = 0; j < SIM_STAGE_COUNT; j++) {
        b.us[j] = median(per[j], n);
        b.total_us += b.us[j];
    }
    b.muscle_us = b.us[SIM_STAGE_GEOMETRY] + b.us[SIM_STAGE_LAWS] + b.us[SIM_STAGE_APPLY];
    return b;
}

static void bench_muscle_share(double full_rate) {
    section("share of the step in the muscle module");
    double cc = clock_cost_seconds();
    ElbowModel *m = load(ELBOW_SCENE, NULL, 0);
    /* the profiled step must follow the plain one exactly */
    SimState *a = make_sim(m), *b = make_sim(m);
    b->profile_on = 1;
    for (int k = 0; k < 2000; k++) {
        sim_step(a);
        sim_step(b);
    }
    double dflex = fabs(a->flexion - b->flexion), dpro = fabs(a->pronation - b->pronation);
    sim_destroy(a);
    sim_destroy(b);
    Breakdown br = measure_breakdown(m, g_steps, cc);
    double step_us = 1e6 / full_rate;
    double share = br.muscle_us / step_us;
    row("muscle module (9 paths + laws + apply) share of sim_step", 100.0 * share, "% of step", "< 15%",
        share < 0.15);
    row("ODE dWorldStep share of sim_step", 100.0 * br.us[SIM_STAGE_INTEGRATE] / step_us, "% of step", NULL,
        0);
    char stages[512];
    size_t sl = 0;
    stages[0] = '\0';
    for (int j = 0; j < SIM_STAGE_COUNT; j++)
        sl += (size_t)snprintf(stages + sl, sizeof stages - sl, "%s%s %.3f us", j ? ", " : "",
                               sim_stage_names[j], br.us[j]);
    detail("stage times per step (sim_step's profile, clock read %.0f ns subtracted per stage): %s; "
           "sum %.3f us vs unprofiled sim_step %.3f us (rest: the calls and the clock reads: %.3f us)",
           1e9 * cc, stages, br.total_us, step_us, step_us - br.total_us);
    detail(
        "profiled vs plain sim_step after 2000 steps: |d flexion| %.3g rad, |d pronation| %.3g rad (0 = same "
        "trajectory)",
        dflex, dpro);
    /* cross-check: sim_step with the muscles removed */
    int nm = m->nmuscles;
    m->nmuscles = 0;
    StepRuns r0 = time_stepping(m, g_steps);
    m->nmuscles = nm;
    double us0 = 1e6 / median(r0.rate, r0.n);
    detail("cross-check: sim_step with nmuscles = 0: %.3f us/step -> muscles cost %.3f us = %.1f%% of the 9-muscle "
           "step (the arm then moves differently, so this is only a check)",
           us0, step_us - us0, 100.0 * (step_us - us0) / step_us);
    unload(m);
}

/* ---------------------------------------------------------------- growth --- */

/* m's muscles -> n copies (cyclic over the first `pool` muscles), renamed, forces scaled
 * by `scale` so that the arm moves about as with the original muscles */
static void grow_muscles(ElbowModel *m, int n, int pool, double scale) {
    MuscleDef *src = malloc((size_t)pool * sizeof *src);
    if (!src) die("out of memory", NULL);
    memcpy(src, m->muscles, (size_t)pool * sizeof *src);
    MuscleDef *d = realloc(m->muscles, (size_t)n * sizeof *d);
    if (!d) die("out of memory", NULL);
    for (int i = 0; i < n; i++) {
        d[i] = src[i % pool];
        snprintf(d[i].name, sizeof d[i].name, "%.40s_%d", src[i % pool].name, i);
        LinearHillParams *p = &d[i].linear_hill;
        p->kse *= scale;
        p->kpe *= scale;
        p->damping_b *= scale;
        p->max_tension *= scale;
        p->st_amplitude *= scale;
        p->st_y_offset *= scale;
        p->st_lower_output *= scale;
        p->st_upper_output *= scale;
        d[i].hill_flv.max_isometric_force *= scale;
    }
    free(src);
    m->muscles = d;
    m->nmuscles = n;
}

static void linfit(const double *x, const double *y, int n, double *a, double *b, double *r2) {
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int i = 0; i < n; i++) {
        sx += x[i];
        sy += y[i];
        sxx += x[i] * x[i];
        sxy += x[i] * y[i];
    }
    *b = (n * sxy - sx * sy) / (n * sxx - sx * sx);
    *a = (sy - *b * sx) / n;
    double my = sy / n, ssr = 0, sst = 0;
    for (int i = 0; i < n; i++) {
        double e = y[i] - (*a + *b * x[i]);
        ssr += e * e;
        sst += (y[i] - my) * (y[i] - my);
    }
    *r2 = sst > 0 ? 1.0 - ssr / sst : 1.0;
}

static void growth_series(const char *label, int pool_muscle, int three_point) {
    static const int NS[] = {9, 50, 200, 1000};
    const int nn = 4;
    double x[4], y[4], ym[4];
    ElbowModel *base = load(ELBOW_SCENE, NULL, 0);
    int nm0 = base->nmuscles;
    base->nmuscles = 0;
    StepRuns r0 = time_stepping(base, g_steps);
    base->nmuscles = nm0;
    double us0 = 1e6 / median(r0.rate, r0.n);
    unload(base);
    double cc = clock_cost_seconds();
    char line[512] = "";
    size_t ln = 0;
    for (int k = 0; k < nn; k++) {
        ElbowModel *m = load(ELBOW_SCENE, NULL, 0);
        if (pool_muscle >= 0) {
            /* copies of one muscle: move it to the front, pool of 1 */
            MuscleDef one = m->muscles[pool_muscle];
            m->muscles[0] = one;
            grow_muscles(m, NS[k], 1, 1.0 / NS[k]);
        } else {
            grow_muscles(m, NS[k], nm0, 9.0 / NS[k]);
        }
        long steps = g_steps * 9 / NS[k];
        if (steps < (g_quick ? 400 : 2000)) steps = g_quick ? 400 : 2000;
        StepRuns r = time_stepping(m, steps);
        Breakdown b = measure_breakdown(m, steps, cc);
        x[k] = NS[k];
        y[k] = 1e6 / median(r.rate, r.n);
        ym[k] = b.muscle_us;
        ln += (size_t)snprintf(line + ln, sizeof line - ln, "%sN=%d: %.2f us/step, muscle stage %.3f us = %.1f ns/muscle, "
                               "(step - step(0 muscles))/N = %.1f ns%s", k ? "; " : "", NS[k], y[k], ym[k],
                               1e3 * ym[k] / NS[k], 1e3 * (y[k] - us0) / NS[k], r.fault ? " FAULT" : "");
        unload(m);
    }
    double a, b, r2, am, bm, r2m;
    linfit(x, y, nn, &a, &b, &r2);
    linfit(x, ym, nn, &am, &bm, &r2m);
    char nm[200];
    snprintf(nm, sizeof nm, "per-muscle cost, %s (slope of sim_step time)", label);
    if (three_point)
        row(nm, 1e3 * b, "ns/muscle/step", "< 100 ns (0.1 us)", b < 0.1);
    else
        row(nm, 1e3 * b, "ns/muscle/step", NULL, 0);
    snprintf(nm, sizeof nm, "linearity R^2, %s, N = 9..1000", label);
    row(nm, r2, "", NULL, 0);
    detail("%s: fit step = %.2f us + %.1f ns x N (R^2 %.6f); muscle stage alone: %.1f ns x N (R^2 %.6f); "
           "0 muscles: %.2f us/step", label, a, 1e3 * b, r2, 1e3 * bm, r2m, us0);
    detail("%s: %s", label, line);
}

static void bench_growth(void) {
    section("cost growth with the number of muscles");
    growth_series("nine-muscle mix (cyclic copies; 2-4 points, 7 of 9 wrapped)", -1, 0);
    ElbowModel *m = load(ELBOW_SCENE, NULL, 0);
    int bu = model_find_muscle(m, "biceps_ulna");
    if (bu < 0 || m->muscles[bu].npoints != 3 || m->muscles[bu].nwraps != 0) die("biceps_ulna is not a 3-point path", NULL);
    unload(m);
    growth_series("three-point path, no wrap (copies of biceps_ulna)", bu, 1);
}

/* --------------------------------------------------------------- start-up --- */

static void bench_startup_shipped(void) {
    section("start-up with the shipped meshes");
    double tp[MAX_RUNS], tf[MAX_RUNS], tc[MAX_RUNS], tt[MAX_RUNS];
    int n = 0;
    for (int run = -1; run < g_runs; run++) {
        ElbowModel *m = calloc(1, sizeof *m);
        ElbowError err = {0, ""};
        double t0 = now();
        model_init(m);
        if (scene_load(ELBOW_SCENE, NULL, 0, m, &err)) die("scene_load", &err);
        double t1 = now();
        dInitODE2(0);
        if (model_finalize(m, &err)) die("model_finalize", &err);
        dCloseODE();
        double t2 = now();
        SimState *s = make_sim(m);
        double t3 = now();
        sim_destroy(s);
        unload(m);
        if (run >= 0) {
            tp[n] = t1 - t0;
            tf[n] = t2 - t1;
            tc[n] = t3 - t2;
            tt[n] = t3 - t0;
            n++;
        }
    }
    double tot = median(tt, n);
    row("start-up in process: parse + 4 meshes + mass + sim_create", 1e3 * tot, "ms", "< 100 ms", tot < 0.1);
    detail("start-up split (medians): scene parse %.2f ms, mesh import + checks + mass %.2f ms, sim_create %.2f ms",
           1e3 * median(tp, n), 1e3 * median(tf, n), 1e3 * median(tc, n));
    /* per-mesh import and check */
    const char *meshes[] = {"humerus", "ulna", "radius", "hand"};
    double tl = 0, tk = 0;
    int ntri = 0;
    for (int i = 0; i < 4; i++) {
        char path[512], msg[512];
        snprintf(path, sizeof path, SRC "/meshes/%s.obj", meshes[i]);
        double l[MAX_RUNS], c[MAX_RUNS];
        for (int run = 0; run < g_runs; run++) {
            Mesh me;
            double t0 = now();
            if (mesh_load(path, NULL, &me, msg, sizeof msg)) die(msg, NULL);
            double t1 = now();
            mesh_check_solid(&me, msg, sizeof msg);
            double t2 = now();
            ntri += run == 0 ? me.ntriangles : 0;
            mesh_free(&me);
            l[run] = t1 - t0;
            c[run] = t2 - t1;
        }
        tl += median(l, g_runs);
        tk += median(c, g_runs);
    }
    detail("shipped meshes (%d triangles in all): assimp import %.2f ms, mesh_check_solid %.2f ms (sums of medians)",
           ntri, 1e3 * tl, 1e3 * tk);
    /* as a fresh process: `elbowsim check` (dynamic loading of ODE, assimp, OSMesa, PLplot...) */
    double w[MAX_RUNS];
    long rss = 0;
    n = 0;
    for (int run = -1; run < g_runs; run++) {
        char *argv[] = {(char *)ELBOWSIM_EXE, (char *)"check", (char *)ELBOW_SCENE, NULL};
        char out[4096];
        struct rusage ru;
        double wall;
        int rc = run_child(argv, out, sizeof out, &ru, &wall);
        if (rc) {
            detail("elbowsim check failed (exit %d): %s", rc, out);
            return;
        }
        if (run >= 0) w[n++] = wall;
        rss = ru.ru_maxrss;
    }
    row("start-up as a process: `elbowsim check scenes/elbow.yaml` wall", 1e3 * median(w, n), "ms", NULL, 0);
    /* the same process doing nothing: loading the shared libraries (OSMesa pulls in LLVM) */
    double wv[MAX_RUNS];
    long rssv = 0;
    int nv = 0;
    for (int run = -1; run < g_runs; run++) {
        char *argv[] = {(char *)ELBOWSIM_EXE, (char *)"--version", NULL};
        char out[256];
        struct rusage ru;
        double wall;
        if (run_child(argv, out, sizeof out, &ru, &wall)) break;
        if (run >= 0) wv[nv++] = wall;
        rssv = ru.ru_maxrss;
    }
    if (nv) row("process baseline: `elbowsim --version` wall (library loading)", 1e3 * median(wv, nv), "ms", NULL, 0);
    detail("`elbowsim check` peak RSS %.1f MiB; `elbowsim --version` peak RSS %.1f MiB", rss / 1024.0, rssv / 1024.0);
}

/* closed UV sphere, radius 4 cm at the origin: nlon x (nlat - 1) vertices + 2 poles,
 * 2 nlon (nlat - 1) triangles (1000 x 501 -> 1,000,000), outward counter-clockwise */
typedef struct {
    float (*v)[3];
    uint32_t (*f)[3];
    long nv, nf;
} Sphere;

static Sphere make_sphere(int nlon, int nlat, double r) {
    Sphere s;
    s.nv = 2 + (long)nlon * (nlat - 1);
    s.nf = 2L * nlon * (nlat - 1);
    s.v = malloc((size_t)s.nv * sizeof *s.v);
    s.f = malloc((size_t)s.nf * sizeof *s.f);
    if (!s.v || !s.f) die("out of memory", NULL);
    long k = 0;
    s.v[k][0] = 0, s.v[k][1] = (float)r, s.v[k][2] = 0, k++; /* north pole (+y) */
    for (int i = 1; i < nlat; i++) {
        double th = M_PI * i / nlat;
        for (int j = 0; j < nlon; j++) {
            double ph = 2 * M_PI * j / nlon;
            s.v[k][0] = (float)(r * sin(th) * cos(ph));
            s.v[k][1] = (float)(r * cos(th));
            s.v[k][2] = (float)(-r * sin(th) * sin(ph));
            k++;
        }
    }
    s.v[k][0] = 0, s.v[k][1] = (float)-r, s.v[k][2] = 0;
    uint32_t south = (uint32_t)k;
#define RING(i, j) ((uint32_t)(1 + (long)((i) - 1) * nlon + ((j) % nlon)))
    long f = 0;
    for (int j = 0; j < nlon; j++) {
        s.f[f][0] = 0, s.f[f][1] = RING(1, j), s.f[f][2] = RING(1, j + 1), f++;
    }
    for (int i = 1; i < nlat - 1; i++)
        for (int j = 0; j < nlon; j++) {
            uint32_t a = RING(i, j), b = RING(i, j + 1), c = RING(i + 1, j), d = RING(i + 1, j + 1);
            s.f[f][0] = a, s.f[f][1] = c, s.f[f][2] = d, f++;
            s.f[f][0] = a, s.f[f][1] = d, s.f[f][2] = b, f++;
        }
    for (int j = 0; j < nlon; j++) {
        s.f[f][0] = south, s.f[f][1] = RING(nlat - 1, j + 1), s.f[f][2] = RING(nlat - 1, j), f++;
    }
#undef RING
    return s;
}

static void write_obj(const Sphere *s, const char *path) {
    FILE *f = fopen(path, "w");
    if (!f) die(path, NULL);
    fprintf(f, "# elbow_bench sphere, %ld triangles\n", s->nf);
    for (long i = 0; i < s->nv; i++) fprintf(f, "v %.9g %.9g %.9g\n", s->v[i][0], s->v[i][1], s->v[i][2]);
    for (long i = 0; i < s->nf; i++) fprintf(f, "f %u %u %u\n", s->f[i][0] + 1, s->f[i][1] + 1, s->f[i][2] + 1);
    if (fclose(f)) die(path, NULL);
}

static void write_stl(const Sphere *s, const char *path) {
    FILE *f = fopen(path, "wb");
    if (!f) die(path, NULL);
    char header[80];
    memset(header, 0, sizeof header);
    snprintf(header, sizeof header, "elbow_bench sphere binary STL");
    fwrite(header, 1, 80, f);
    uint32_t n = (uint32_t)s->nf;
    fwrite(&n, 4, 1, f);
    for (long i = 0; i < s->nf; i++) {
        const float *a = s->v[s->f[i][0]], *b = s->v[s->f[i][1]], *c = s->v[s->f[i][2]];
        float u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]}, w[3] = {c[0] - a[0], c[1] - a[1], c[2] - a[2]};
        float nrm[3] = {u[1] * w[2] - u[2] * w[1], u[2] * w[0] - u[0] * w[2], u[0] * w[1] - u[1] * w[0]};
        float l = sqrtf(nrm[0] * nrm[0] + nrm[1] * nrm[1] + nrm[2] * nrm[2]);
        if (l > 0) nrm[0] /= l, nrm[1] /= l, nrm[2] /= l;
        unsigned char rec[50];
        memcpy(rec, nrm, 12);
        memcpy(rec + 12, a, 12);
        memcpy(rec + 24, b, 12);
        memcpy(rec + 36, c, 12);
        rec[48] = rec[49] = 0;
        fwrite(rec, 1, 50, f);
    }
    if (fclose(f)) die(path, NULL);
}

static void write_ply(const Sphere *s, const char *path) {
    FILE *f = fopen(path, "wb");
    if (!f) die(path, NULL);
    fprintf(f, "ply\nformat binary_little_endian 1.0\ncomment elbow_bench sphere\nelement vertex %ld\n"
               "property float x\nproperty float y\nproperty float z\nelement face %ld\n"
               "property list uchar int vertex_indices\nend_header\n",
            s->nv, s->nf);
    fwrite(s->v, sizeof *s->v, (size_t)s->nv, f);
    for (long i = 0; i < s->nf; i++) {
        unsigned char rec[13];
        rec[0] = 3;
        memcpy(rec + 1, s->f[i], 12);
        fwrite(rec, 1, 13, f);
    }
    if (fclose(f)) die(path, NULL);
}

/* child: load elbow.yaml with the hand mesh replaced (mass from the mesh volume) */
static int child_startup(const char *mesh) {
    char mset[600];
    snprintf(mset, sizeof mset, "model.bodies.hand.mesh=%s", mesh);
    const char *ov[] = {mset, "model.bodies.hand.mass=null", "model.bodies.hand.com=null",
                        "model.bodies.hand.inertia=null", "model.bodies.hand.density=1100",
                        "model.bodies.hand.translation=[0, -0.323, 0.008]"};
    ElbowModel *m = calloc(1, sizeof *m);
    ElbowError err = {0, ""};
    double t0 = now();
    model_init(m);
    if (scene_load(ELBOW_SCENE, ov, 6, m, &err)) die("scene_load", &err);
    double t1 = now();
    dInitODE2(0);
    if (model_finalize(m, &err)) die("model_finalize", &err);
    dCloseODE();
    double t2 = now();
    SimState *s = make_sim(m);
    double t3 = now();
    int hand = model_find_body(m, "hand");
    printf("%.6f %.6f %.6f %.6f %d %.6g\n", t1 - t0, t2 - t1, t3 - t2, t3 - t0, m->meshes[hand].ntriangles,
           m->own_mass[hand].mass);
    sim_destroy(s);
    unload(m);
    return 0;
}

/* child: the mesh steps one by one */
static int child_mesh(const char *mesh) {
    Mesh me;
    char msg[1024];
    double t0 = now();
    if (mesh_load(mesh, NULL, &me, msg, sizeof msg)) {
        fprintf(stderr, "%s\n", msg);
        return 1;
    }
    double t1 = now();
    int bad = mesh_check_solid(&me, msg, sizeof msg);
    double t2 = now();
    dInitODE2(0);
    MassProps p;
    int bad2 = massprops_from_mesh(&me, 1100, &p, msg, sizeof msg);
    double t3 = now();
    dCloseODE();
    printf("%.6f %.6f %.6f %d %d %d\n", t1 - t0, t2 - t1, t3 - t2, me.ntriangles, bad, bad2);
    mesh_free(&me);
    return 0;
}

static void bench_startup_big(void) {
    section("start-up with a 1,000,000-triangle mesh (hand replaced by a sphere)");
    double tg = now();
    Sphere sp = make_sphere(1000, 501, 0.04);
    const char *fmts[] = {"obj", "stl", "ply"};
    const char *names[] = {"ASCII OBJ", "binary STL", "binary PLY"};
    char paths[3][256];
    for (int i = 0; i < 3; i++) snprintf(paths[i], sizeof paths[i], "%s/sphere1m.%s", SCRATCH, fmts[i]);
    write_obj(&sp, paths[0]);
    write_stl(&sp, paths[1]);
    write_ply(&sp, paths[2]);
    detail("generated a closed UV sphere: %ld vertices, %ld triangles, as OBJ/STL/PLY in %.2f s", sp.nv, sp.nf,
           now() - tg);
    free(sp.v);
    free(sp.f);
    int runs = g_quick ? 1 : 5;
    for (int i = 0; i < 3; i++) {
        struct stat st;
        stat(paths[i], &st);
        double tot[MAX_RUNS], parse[MAX_RUNS], fin[MAX_RUNS], cre[MAX_RUNS], wall[MAX_RUNS];
        long rss = 0;
        int n = 0, ntri = 0;
        double mass = 0;
        for (int run = 0; run < runs; run++) {
            char *argv[] = {g_self, (char *)"--child-startup", paths[i], NULL};
            char out[1024];
            struct rusage ru;
            int rc = run_child(argv, out, sizeof out, &ru, &wall[n]);
            if (rc || sscanf(out, "%lf %lf %lf %lf %d %lf", &parse[n], &fin[n], &cre[n], &tot[n], &ntri, &mass) != 6) {
                detail("%s: child failed (exit %d): %s", names[i], rc, out);
                break;
            }
            if (ru.ru_maxrss > rss) rss = ru.ru_maxrss;
            n++;
        }
        if (!n) continue;
        char nm[160];
        double t = median(tot, n);
        snprintf(nm, sizeof nm, "1M-triangle %s: parse + import + mass + sim_create", names[i]);
        row(nm, t, "s", "< 3 s", t < 3.0);
        snprintf(nm, sizeof nm, "1M-triangle %s: peak RSS of the loading process", names[i]);
        row(nm, rss / 1024.0, "MiB", "< 1 GB (953.7 MiB)", rss * 1024.0 < 1e9);
        /* where the time goes */
        char *argv[] = {g_self, (char *)"--child-mesh", paths[i], NULL};
        char out[1024];
        struct rusage ru;
        double w, tl = 0, tc = 0, tm = 0;
        int nt = 0, b1 = 0, b2 = 0;
        if (run_child(argv, out, sizeof out, &ru, &w) == 0)
            sscanf(out, "%lf %lf %lf %d %d %d", &tl, &tc, &tm, &nt, &b1, &b2);
        detail("%s (%.1f MB file, %d triangles, hand mass %.4f kg): parse %.3f s, meshes + mass %.3f s, sim_create "
               "%.3f s (medians of %d fresh processes; process wall %.2f s); alone: mesh_load %.3f s, "
               "mesh_check_solid %.3f s%s, massprops_from_mesh %.3f s%s, peak RSS %.0f MiB",
               names[i], st.st_size / 1e6, ntri, mass, median(parse, n), median(fin, n), median(cre, n), n,
               median(wall, n), tl, tc, b1 ? " (NOT SOLID)" : "", tm, b2 ? " (FAILED)" : "", ru.ru_maxrss / 1024.0);
    }
    if (!getenv("ELBOW_BENCH_KEEP")) for (int i = 0; i < 3; i++) unlink(paths[i]);
}

/* ---------------------------------------------------------------- memory --- */

/* child: the default scene (2 s), simulate only / with its CSV / with CSV and PNG frames
 * at the scene's render settings (640x480, 30 fps) */
static int child_run(const char *mode) {
    char root_mem[200];
    snprintf(root_mem, sizeof root_mem, "output.root=%s/mem", SCRATCH);
    const char *ov[] = {root_mem, "output.name=run"};
    if (strcmp(mode, "render") != 0) {
        RunOptions o;
        memset(&o, 0, sizeof o);
        o.scene_path = ELBOW_SCENE;
        o.overrides = ov;
        o.noverrides = 2;
        o.force = 1;
        o.quiet = 1;
        o.write_output = strcmp(mode, "csv") == 0;
        RunResult res;
        ElbowError err = {0, ""};
        if (run_scene(&o, &res, &err)) die("run_scene", &err);
        printf("%ld 0\n", res.steps);
        return 0;
    }
    ElbowModel *m = load(ELBOW_SCENE, ov, 2);
    SimState *s = make_sim(m);
    RunOutput out;
    ElbowError err = {0, ""};
    if (output_open(&out, m, 1, &err)) die("output_open", &err);
    Renderer *r = render_create(m, &m->render, &err);
    if (!r) die("render_create", &err);
    char dir[1200], path[1300];
    snprintf(dir, sizeof dir, "%s/frames", out.folder.tmp_dir);
    mkdir(dir, 0777);
    const double dt = m->experiment.timestep;
    long nsteps = (long)llround(m->experiment.duration / dt), frame = 0;
    output_row(&out, s);
    for (long k = 0; k <= nsteps; k++) {
        while (s->time + 0.5 * dt >= (double)frame / m->render.fps) {
            snprintf(path, sizeof path, "%s/frame_%06ld.png", dir, frame + 1);
            if (render_draw(r, m, s, &err) || render_write_png(r, path, &err)) die("render", &err);
            frame++;
        }
        if (k == nsteps) break;
        if (sim_step(s)) die("sim_step", NULL);
        output_row(&out, s);
    }
    render_destroy(r);
    RunSummary sum;
    memset(&sum, 0, sizeof sum);
    sum.status = RUN_COMPLETE;
    sum.message = "";
    sum.steps = s->step;
    if (output_finish(&out, m, s, &sum, 1, &err)) die("output_finish", &err);
    printf("%ld %ld\n", s->step, frame);
    sim_destroy(s);
    unload(m);
    return 0;
}

static void bench_memory(void) {
    section("peak memory of a default-scene run (fresh processes)");
    const char *modes[] = {"none", "csv", "render"};
    const char *labels[] = {"default scene, simulate only", "default scene with its CSV (as `elbowsim run`)",
                            "default scene with CSV + PNG frames (640x480, 30 fps)"};
    for (int i = 0; i < 3; i++) {
        long rss[MAX_RUNS];
        double rssd[MAX_RUNS];
        int n = 0;
        long frames = 0;
        for (int run = 0; run < (g_quick ? 3 : 5); run++) {
            char *argv[] = {g_self, (char *)"--child-run", (char *)modes[i], NULL};
            char out[256];
            struct rusage ru;
            double w;
            long st = 0;
            if (run_child(argv, out, sizeof out, &ru, &w)) {
                detail("%s: child failed: %s", labels[i], out);
                break;
            }
            sscanf(out, "%ld %ld", &st, &frames);
            rss[n] = ru.ru_maxrss;
            rssd[n] = ru.ru_maxrss / 1024.0;
            n++;
        }
        if (!n) continue;
        char nm[160];
        snprintf(nm, sizeof nm, "peak RSS: %s", labels[i]);
        row(nm, median(rssd, n), "MiB", NULL, 0);
        if (frames) detail("%s: %ld frames", labels[i], frames);
        (void)rss;
    }
    /* the CLI itself */
    double rssd[MAX_RUNS];
    int n = 0;
    char root_cli[200];
    snprintf(root_cli, sizeof root_cli, "output.root=%s/mem", SCRATCH);
    for (int run = 0; run < (g_quick ? 3 : 5); run++) {
        char *argv[] = {(char *)ELBOWSIM_EXE, (char *)"run", (char *)ELBOW_SCENE, (char *)"--quiet", (char *)"--force",
                        (char *)"--set", root_cli, NULL};
        char out[256];
        struct rusage ru;
        double w;
        if (run_child(argv, out, sizeof out, &ru, &w)) break;
        rssd[n++] = ru.ru_maxrss / 1024.0;
    }
    if (n) row("peak RSS: `elbowsim run scenes/elbow.yaml` (the CLI)", median(rssd, n), "MiB", NULL, 0);
    rm_rf(scratch_path("/mem"));
}

/* ----------------------------------------------------------------- sweep --- */

static void bench_sweep(void) {
    section("parallel sweep (GNU parallel, --set overrides)");
    if (system("command -v parallel >/dev/null 2>&1")) {
        detail("GNU parallel not installed (apt-get install -y parallel): sweep skipped");
        return;
    }
    const char *vals = "20 22 24 26 27 28 30 32";
    char dur[64] = "";
    if (g_quick) snprintf(dur, sizeof dur, " --set experiment.duration=3");
    double tj[2][MAX_RUNS];
    char cmd[2][1024];
    int runs = g_quick ? 3 : 5;
    for (int j = 0; j < 2; j++) {
        snprintf(cmd[j], sizeof cmd[j],
                 "cd %s && parallel -j%d %s run scenes/biceps_impulse.yaml --quiet --force%s "
                 "--set output.root=%s/sweep --set output.name=sweep_{} "
                 "--set experiment.stimuli.biceps_radius_27nA.amplitude_nA={} ::: %s",
                 SRC, j + 1, ELBOWSIM_EXE, dur, SCRATCH, vals);
        for (int run = 0; run < runs; run++) {
            char full[1200];
            snprintf(full, sizeof full, "%s >/dev/null 2>&1", cmd[j]);
            double t0 = now();
            int rc = system(full);
            tj[j][run] = now() - t0;
            if (rc) {
                detail("sweep command failed (%d): %s", rc, cmd[j]);
                return;
            }
        }
    }
    /* one job alone, with its default PNG figures and with --no-plots */
    const char *plots[2] = {"", " --no-plots"};
    double one[2][MAX_RUNS];
    for (int p = 0; p < 2; p++)
        for (int run = 0; run < runs; run++) {
            char full[1200];
            snprintf(full, sizeof full,
                     "cd %s && %s run scenes/biceps_impulse.yaml --quiet --force%s%s --set output.root=%s"
                     "/sweep --set output.name=one >/dev/null 2>&1",
                     SRC, ELBOWSIM_EXE, dur, plots[p], SCRATCH);
            double t0 = now();
            if (system(full)) {
                detail("single run failed: %s", full);
                one[p][run] = NAN;
            } else {
                one[p][run] = now() - t0;
            }
        }
    double t1 = median(tj[0], runs), t2 = median(tj[1], runs);
    row("one biceps_impulse run as a process (with its PNG plots)", median(one[0], runs), "s wall", NULL, 0);
    row("one biceps_impulse run as a process, --no-plots", median(one[1], runs), "s wall", NULL, 0);
    row("sweep of 8 biceps_impulse runs, parallel -j1", t1, "s wall", NULL, 0);
    row("sweep of 8 biceps_impulse runs, parallel -j2", t2, "s wall", NULL, 0);
    row("sweep speed-up -j2 vs -j1 (2 cores)", t1 / t2, "x", NULL, 0);
    detail("command: %s", cmd[0]);
    detail("command: %s", cmd[1]);
    rm_rf(scratch_path("/sweep"));
}

/* ------------------------------------------------------------------ report --- */

static void write_table(FILE *f, const char *cmdline) {
    fprintf(f, "Machine: %s\n\nCommand: `%s`\n\n", g_machine, cmdline);
    fprintf(f, "| case | median | unit | target | met? |\n|---|---:|---|---|---|\n");
    for (int i = 0; i < g_nrows; i++) {
        const Row *r = &g_rows[i];
        char v[64];
        if (fabs(r->value) >= 1000) snprintf(v, sizeof v, "%.0f", r->value);
        else if (fabs(r->value) >= 100) snprintf(v, sizeof v, "%.1f", r->value);
        else if (fabs(r->value) >= 1) snprintf(v, sizeof v, "%.3g", r->value);
        else snprintf(v, sizeof v, "%.4g", r->value);
        fprintf(f, "| %s | %s | %s | %s | %s |\n", r->name, v, r->unit, r->target[0] ? r->target : "-",
                r->met < 0 ? "-" : r->met ? "met" : "**missed**");
    }
    fprintf(f, "\nDetails:\n\n%s", g_details);
}

/* --only a,b,c: is section `name` selected (all when no list) */
static int want(const char *only, const char *name) {
    if (!only) return 1;
    size_t n = strlen(name);
    for (const char *p = only; (p = strstr(p, name)) != NULL; p += n)
        if ((p == only || p[-1] == ',') && (p[n] == 0 || p[n] == ',')) return 1;
    return 0;
}

int main(int argc, char **argv) {
    const char *md = NULL, *only = NULL;
    int sweep = 1;
    /* a child (--child-*) works in its parent's scratch folder */
    int child = argc > 1 && !strncmp(argv[1], "--child-", 8);
    const char *parent_scratch = getenv("ELBOW_BENCH_SCRATCH");
    if (child && parent_scratch && strlen(parent_scratch) < sizeof g_scratch) strcpy(g_scratch, parent_scratch);
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--child-startup") && i + 1 < argc) return child_startup(argv[i + 1]);
        if (!strcmp(argv[i], "--child-mesh") && i + 1 < argc) return child_mesh(argv[i + 1]);
        if (!strcmp(argv[i], "--child-run") && i + 1 < argc) return child_run(argv[i + 1]);
        if (!strcmp(argv[i], "--quick")) g_quick = 1;
        else if (!strcmp(argv[i], "--no-sweep")) sweep = 0;
        else if (!strcmp(argv[i], "--md") && i + 1 < argc) md = argv[++i];
        else if (!strcmp(argv[i], "--only") && i + 1 < argc) only = argv[++i];
        else {
            fprintf(stderr, "usage: elbow_bench [--quick] [--no-sweep] [--md FILE] [--only SECTION,...]\n"
                            "  sections: stepping share growth csv tables render startup bigmesh memory sweep\n");
            return 2;
        }
    }
    if (g_quick) {
        g_runs = 5;
        g_steps = 2000;
    }
    ssize_t k = readlink("/proc/self/exe", g_self, sizeof g_self - 1);
    if (k <= 0) die("readlink /proc/self/exe", NULL);
    g_self[k] = 0;
    if (!mkdtemp(g_scratch)) {
        fprintf(stderr, "elbow_bench: mkdtemp %s: %s\n", g_scratch, strerror(errno));
        return 1;
    }
    setenv("ELBOW_BENCH_SCRATCH", g_scratch, 1); /* for the --child-* processes */
    atexit(remove_scratch);                      /* also when die() ends the bench */
    machine_info();
    double t_all = now();
    double full_rate = 0;
    if (want(only, "stepping") || want(only, "share") || want(only, "csv")) bench_stepping(&full_rate);
    if (want(only, "share")) bench_muscle_share(full_rate);
    if (want(only, "growth")) bench_growth();
    if (want(only, "csv")) bench_csv(full_rate);
    if (want(only, "tables")) bench_tables();
    if (want(only, "render")) bench_render();
    if (want(only, "startup")) bench_startup_shipped();
    if (want(only, "bigmesh")) bench_startup_big();
    if (want(only, "memory")) bench_memory();
    if (sweep && want(only, "sweep")) bench_sweep();
    char cmdline[512] = "build/bench/elbow_bench";
    for (int i = 1; i < argc; i++) {
        strncat(cmdline, " ", sizeof cmdline - strlen(cmdline) - 1);
        strncat(cmdline, argv[i], sizeof cmdline - strlen(cmdline) - 1);
    }
    printf("\n== summary (%.0f s)\n\n", now() - t_all);
    write_table(stdout, cmdline);
    if (md) {
        FILE *f = fopen(md, "w");
        if (!f) die(md, NULL);
        write_table(f, cmdline);
        fclose(f);
    }
    return 0;
}
