/* Run driver: scene -> model -> state -> step loop -> output. */
#include "run.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <sys/stat.h>
#include <unistd.h>

#include "model_check.h"
#include "model_meshes.h"
#include "interrupt.h"
#include "kinematics.h"
#include "output.h"
#include "path.h"
#include "plot.h"
#include "frame_writer.h"
#include "render.h"
#include "scene.h"
#include "vec3.h"

void run_install_signal_handlers(void) { elbow_interrupt_install(); }

int run_interrupted(void) { return elbow_interrupted() != 0; }

int run_set_render_threads(int png_writers) {
    const char *set = getenv("LP_NUM_THREADS");
    if (set) return atoi(set);
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    if (cores < 1) return -1;
    long left = cores - png_writers;
    if (left < 2) left = 0;
    char v[32];
    snprintf(v, sizeof v, "%ld", left);
    setenv("LP_NUM_THREADS", v, 0);
    return (int)left;
}

double run_now_seconds(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* meshes and mass properties; these go through ODE, hence the init/close pair */
static int finalize_model(ElbowModel *m, ElbowError *err) {
    dInitODE2(0);
    int rc = model_finalize(m, err);
    dCloseODE();
    return rc;
}

int run_load_model(const char *scene, const char *const *overrides, int noverrides,
                   ElbowModel *m, ElbowError *err) {
    model_init(m);
    if (scene_load(scene, overrides, noverrides, m, err)) return err->code;
    return finalize_model(m, err);
}

/* Progress of a run on stderr. On a terminal one line redrawn every 0.5 s; off a terminal (a
 * batch job, CI, a log file) a plain line every RUN_PROGRESS_INTERVAL_S of wall time (the
 * environment variable ELBOW_PROGRESS_INTERVAL_S sets another, on a terminal too), the first
 * once the run has lasted that long. Simulated time, percentage, wall time, ETA, frames written, bytes on disk. */
#define RUN_PROGRESS_INTERVAL_S 10.0

typedef struct {
    int on;              /* progress shown at all (not --quiet, or a sweep's run) */
    int tty;             /* stderr is a terminal */
    double interval;     /* [s] wall time between lines */
    double next;         /* [s] run_now_seconds() of the next line */
    const char *label;   /* "run 2 of 4" or NULL */
    double frame_bytes;  /* PNG bytes written so far */
    int drawn;           /* a terminal line is on screen */
} Progress;

static double progress_interval(void) {
    const char *e = getenv("ELBOW_PROGRESS_INTERVAL_S");
    char *end;
    double v = e ? strtod(e, &end) : RUN_PROGRESS_INTERVAL_S;
    return e && *end == '\0' && v >= 0.0 && v < 1e9 ? v : RUN_PROGRESS_INTERVAL_S;
}

static void progress(Progress *p, const SimState *s, double duration, double t0, long frames, long nframes,
                     double csv_bytes) {
    double wall = run_now_seconds() - t0;
    char eta[32] = "?";
    if (s->time > 0) snprintf(eta, sizeof eta, "%.1f s", wall * (duration - s->time) / s->time);
    char fr[64] = "";
    if (nframes > 0) snprintf(fr, sizeof fr, ", %ld of %ld frames", frames, nframes);
    double mb = (csv_bytes + p->frame_bytes) / 1e6;
    char lab[80] = "";
    if (p->label) snprintf(lab, sizeof lab, "[%s] ", p->label);
    if (p->tty) {
        fprintf(stderr, "\r  %st = %7.2f / %.2f s  (%3.0f%%, %.1f s wall, ETA %s%s, %.3g MB on disk)  ", lab, s->time,
                duration, 100.0 * s->time / duration, wall, eta, fr, mb);
        p->drawn = 1;
    } else {
        fprintf(stderr, "elbowsim: progress: %st = %.2f / %.2f s (%.0f%%), %.1f s wall, ETA %s%s, %.3g MB on disk\n", lab,
                s->time, duration, 100.0 * s->time / duration, wall, eta, fr, mb);
    }
    fflush(stderr);
}

/* a step of the run after the loop (plotting, the video): a plain line before and after */
static double stage_begin(const Progress *p, const char *what) {
    if (!p->on) return 0.0;
    fprintf(stderr, "elbowsim: %s%s%s ...\n", p->label ? p->label : "", p->label ? ": " : "", what);
    fflush(stderr);
    return run_now_seconds();
}

static void stage_end(const Progress *p, const char *what, double started) {
    if (!p->on) return;
    fprintf(stderr, "elbowsim: %s%s%s done in %.1f s\n", p->label ? p->label : "", p->label ? ": " : "", what,
            run_now_seconds() - started);
    fflush(stderr);
}

long run_moment_arms(const ElbowModel *m, int coordinate, double step_deg, double *q_rad, double *arms,
                     long capacity, ElbowError *err) {
    const ElbowDef *d = &m->elbow;
    double lo = coordinate == COORD_FLEXION ? d->flexion_min : d->pronation_min;
    double hi = coordinate == COORD_FLEXION ? d->flexion_max : d->pronation_max;
    double other = coordinate == COORD_FLEXION ? m->experiment.initial_pronation : m->experiment.initial_flexion;
    long rows = 0;
    /* the rows first (the same accumulation of q as below, hence the same count) */
    for (double q = lo; q <= hi + 1e-9; q += DEG2RAD(step_deg)) rows++;
    if (!q_rad || !arms) return rows;
    /* the paths at a pose from the arm's kinematics (no ODE): moment arms are geometry */
    long r = 0;
    for (double q = lo; q <= hi + 1e-9 && r < capacity; q += DEG2RAD(step_deg), r++) {
        ArmPose pose;
        if (coordinate == COORD_FLEXION) kinematics_pose(m, q, other, 0, 0, &pose);
        else kinematics_pose(m, other, q, 0, 0, &pose);
        PathPoses ps = kinematics_path_poses(&pose);
        q_rad[r] = q;
        for (int i = 0; i < m->nmuscles; i++) {
            MuscleState ms;
            memset(&ms, 0, sizeof ms);
            path_compute(m, i, &ps, &ms);
            if (!(ms.length > 0)) {
                elbow_fail(err, ELBOW_EXIT_SCENE, "%s: muscle '%s': its path has zero length (coincident points)",
                           m->scene_path, m->muscles[i].name);
                return -ELBOW_EXIT_SCENE;
            }
            arms[r * m->nmuscles + i] = ms.moment_arm[coordinate];
        }
    }
    return rows;
}

int run_moment_arm_table(const ElbowModel *m, int coordinate, double step_deg, FILE *f, ElbowError *err) {
    return run_moment_arm_table_units(m, coordinate, step_deg, 0, f, err);
}

int run_moment_arm_table_units(const ElbowModel *m, int coordinate, double step_deg, int cm, FILE *f, ElbowError *err) {
    long rows = run_moment_arms(m, coordinate, step_deg, NULL, NULL, 0, err);
    double *q = malloc(((size_t)rows + 1) * sizeof *q);
    double *arms = malloc(((size_t)rows + 1) * ((size_t)m->nmuscles + 1) * sizeof *arms);
    if (!q || !arms) {
        free(q);
        free(arms);
        return elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    }
    long got = run_moment_arms(m, coordinate, step_deg, q, arms, rows, err);
    if (got < 0) {
        free(q);
        free(arms);
        return (int)-got;
    }
    double other = coordinate == COORD_FLEXION ? m->experiment.initial_pronation : m->experiment.initial_flexion;
    fprintf(f, "# moment arms [%s] (-dL/dq, positive = %s) over %s [deg]; %s held at %.1f deg\n", cm ? "cm" : "m",
            coordinate == COORD_FLEXION ? "flexor" : "pronator", coordinate_name((Coordinate)coordinate),
            coordinate_name(coordinate == COORD_FLEXION ? COORD_PRONATION : COORD_FLEXION), RAD2DEG(other));
    fprintf(f, "%s_deg", coordinate_name((Coordinate)coordinate));
    for (int i = 0; i < m->nmuscles; i++) fprintf(f, ",%s", m->muscles[i].name);
    fputc('\n', f);
    for (long r = 0; r < rows; r++) {
        fprintf(f, "%.1f", RAD2DEG(q[r]));
        for (int i = 0; i < m->nmuscles; i++) fprintf(f, cm ? ",%.2f" : ",%.4f", (cm ? 100.0 : 1.0) * arms[r * m->nmuscles + i]);
        fputc('\n', f);
        if (ferror(f)) break;
    }
    free(q);
    free(arms);
    errno = 0;
    if (fflush(f) != 0 || ferror(f)) {
        int e = errno ? errno : EIO;
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "writing the moment-arm table to %s failed: %s",
                          f == stdout ? "standard output" : "its file", strerror(e));
    }
    return 0;
}

/* one coordinate's "a" or "a:b:s" (degrees) */
static int parse_range(const char *s, size_t n, RunPoseRange *r) {
    char buf[128];
    if (n == 0 || n >= sizeof buf) return 1;
    memcpy(buf, s, n);
    buf[n] = '\0';
    double a, b, st;
    char *end;
    a = strtod(buf, &end);
    if (end == buf || !isfinite(a)) return 1;
    if (*end == '\0') {
        r->lo = r->hi = DEG2RAD(a);
        r->step = 0;
        return 0;
    }
    char *p = end;
    if (*p != ':') return 1;
    b = strtod(p + 1, &end);
    if (end == p + 1 || *end != ':' || !isfinite(b)) return 1;
    p = end;
    st = strtod(p + 1, &end);
    if (end == p + 1 || *end || !(st > 0) || !(b >= a) || (b - a) / st > 10000) return 1;
    r->lo = DEG2RAD(a);
    r->hi = DEG2RAD(b);
    r->step = DEG2RAD(st);
    return 0;
}

int run_parse_pose(const char *text, const ElbowModel *m, RunPoseRange range[2], ElbowError *err) {
    range[0] = (RunPoseRange){m->experiment.initial_flexion, m->experiment.initial_flexion, 0};
    range[1] = (RunPoseRange){m->experiment.initial_pronation, m->experiment.initial_pronation, 0};
    int seen[2] = {0, 0};
    const char *p = text;
    while (*p) {
        const char *comma = strchr(p, ',');
        size_t n = comma ? (size_t)(comma - p) : strlen(p);
        const char *eq = memchr(p, '=', n);
        int c = -1;
        if (eq)
            for (int k = 0; k < COORDINATE_COUNT; k++)
                if ((size_t)(eq - p) == strlen(coordinate_names[k]) && !strncmp(p, coordinate_names[k], (size_t)(eq - p)))
                    c = k;
        if (c < 0 || seen[c] || parse_range(eq + 1, n - (size_t)(eq + 1 - p), &range[c]))
            return elbow_fail(err, ELBOW_EXIT_USAGE,
                              "--pose takes flexion=DEG,pronation=DEG, each a value or a range FROM:TO:STEP (e.g. "
                              "flexion=0:150:15,pronation=0), not '%.200s'",
                              text);
        seen[c] = 1;
        p += n + (comma ? 1 : 0);
        if (comma && !*p) return elbow_fail(err, ELBOW_EXIT_USAGE, "--pose: nothing after the last ',' in '%.200s'", text);
    }
    return 0;
}

/* number of values of a range (the same accumulation the loops use) */
static long range_count(const RunPoseRange *r) {
    if (r->step <= 0) return 1;
    return (long)floor((r->hi - r->lo) / r->step + 1e-9) + 1;
}

int run_lengths_table(const ElbowModel *m, const RunPoseRange range[2], FILE *f, ElbowError *err) {
    MuscleLengths *l = calloc((size_t)m->nmuscles + 1, sizeof *l);
    if (!l) return elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    fprintf(f, "# muscle-tendon lengths of %s: path, fibre and tendon lengths [m] (rigid tendon), fibre / optimal "
               "fibre length [-], passive force along the path [N]; laws without a fibre (linear-hill): path only\n",
            m->scene_path);
    fputs("flexion_deg,pronation_deg,muscle,law,path_length_m,fiber_length_m,tendon_length_m,fiber_length_norm,"
          "passive_force_N\n",
          f);
    long nf = range_count(&range[0]), np = range_count(&range[1]);
    int rc = 0;
    for (long a = 0; a < nf && !rc; a++) {
        double qf = range[0].lo + (double)a * range[0].step;
        for (long b = 0; b < np && !rc; b++) {
            double qp = range[1].lo + (double)b * range[1].step;
            if ((rc = check_muscle_lengths(m, qf, qp, l, err))) break;
            for (int i = 0; i < m->nmuscles; i++) {
                fprintf(f, "%.6g,%.6g,%s,%s,%.6f", RAD2DEG(qf), RAD2DEG(qp), m->muscles[i].name,
                        muscle_law_names[m->muscles[i].law], l[i].path_length);
                if (l[i].has_fiber)
                    fprintf(f, ",%.6f,%.6f,%.5f,%.6g\n", l[i].fiber_length, l[i].tendon_length, l[i].fiber_length_norm,
                            l[i].passive_force);
                else
                    fputs(",,,,\n", f);
            }
            if (ferror(f)) break;
        }
    }
    free(l);
    if (rc) return rc;
    errno = 0;
    if (fflush(f) != 0 || ferror(f)) {
        int e = errno ? errno : EIO;
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "writing the lengths table to %s failed: %s",
                          f == stdout ? "standard output" : "its file", strerror(e));
    }
    return 0;
}

/* finalizes a parsed model (meshes, mass) and runs it; takes ownership of m */
static int run_model(const RunOptions *opt, ElbowModel *m, double t_setup, RunResult *res, ElbowError *err);

int run_scene(const RunOptions *opt, RunResult *res, ElbowError *err) {
    memset(res, 0, sizeof *res);
    double t_setup = run_now_seconds();
    ElbowModel *m = calloc(1, sizeof *m);
    if (!m) return elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    model_init(m);
    int rc = scene_load(opt->scene_path, opt->overrides, opt->noverrides, m, err);
    if (!rc && opt->write_output && m->sweep.nkeys > 0) {
        /* a design of runs is sweep.c's (elbowsim sweep / run --sweep-index), which runs
         * each row as a plain scene */
        rc = elbow_fail(err, ELBOW_EXIT_USAGE, "%s holds a sweep: run it with `elbowsim sweep` (or `elbowsim run`, "
                        "which runs the whole design), or one row with --sweep-index", opt->scene_path);
    } else if (!rc) {
        return run_model(opt, m, t_setup, res, err);
    }
    model_free(m);
    free(m);
    return rc;
}

/* frees what run_model owns */
static int run_model_end(ElbowModel *m, SimState *s, int rc) {
    sim_destroy(s);
    model_free(m);
    free(m);
    return rc;
}

/* extremes over the run, for the summary (one pass over the muscles per step, no allocation) */
static void run_track(RunResult *res, const ElbowModel *m, const SimState *s) {
    res->min_flexion = fmin(res->min_flexion, s->flexion);
    res->max_flexion = fmax(res->max_flexion, s->flexion);
    res->min_pronation = fmin(res->min_pronation, s->pronation);
    res->max_pronation = fmax(res->max_pronation, s->pronation);
    for (int i = 0; i < m->nmuscles && i < RUN_MAX_REPORTED_MUSCLES; i++)
        res->peak_tension[i] = fmax(res->peak_tension[i], s->muscle[i].tension);
}

/* the run's summary measures, a "summary:" block of metadata.yaml (gathered by sweeps) */
static char *run_summary_yaml(const RunResult *res, const ElbowModel *m, const SimState *s) {
    char *text = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&text, &len);
    if (!f) return NULL;
    int nm = m->nmuscles < RUN_MAX_REPORTED_MUSCLES ? m->nmuscles : RUN_MAX_REPORTED_MUSCLES;
    fputs("summary:\n", f);
    fprintf(f, "  final_flexion_deg: %.17g\n  final_pronation_deg: %.17g\n  final_elevation_deg: %.17g\n",
            RAD2DEG(s->flexion), RAD2DEG(s->pronation), RAD2DEG(s->forearm_elevation));
    fprintf(f, "  final_flexion_rate_deg_s: %.17g\n  final_pronation_rate_deg_s: %.17g\n", RAD2DEG(s->flexion_rate),
            RAD2DEG(s->pronation_rate));
    fprintf(f, "  min_flexion_deg: %.17g\n  max_flexion_deg: %.17g\n  min_pronation_deg: %.17g\n  max_pronation_deg: %.17g\n",
            RAD2DEG(res->min_flexion), RAD2DEG(res->max_flexion), RAD2DEG(res->min_pronation), RAD2DEG(res->max_pronation));
    fprintf(f, "  max_joint_gap_m: %.17g\n  max_ulna_axial_rad: %.17g\n", res->max_residual, res->max_axial);
    fprintf(f, "  stop_contacts: %ld\n", s->warning[SIM_WARN_STOP_IMPACT].count);
    fputs("  peak_tension_N:\n", f);
    for (int i = 0; i < nm; i++) fprintf(f, "    %s: %.17g\n", m->muscles[i].name, res->peak_tension[i]);
    fputs("  final_tension_N:\n", f);
    for (int i = 0; i < nm; i++) fprintf(f, "    %s: %.17g\n", m->muscles[i].name, s->muscle[i].tension);
    if (fclose(f) != 0) {
        free(text);
        return NULL;
    }
    return text;
}

static int run_model(const RunOptions *opt, ElbowModel *m, double t_setup, RunResult *res, ElbowError *err) {
    int rc = finalize_model(m, err);
    if (rc) return run_model_end(m, NULL, rc);
    if (!opt->quiet)
        for (int i = 0; i < m->nwarnings; i++) fprintf(stderr, "elbowsim: warning: %s\n", m->warnings[i]);
    SimState *s = sim_create(m, err);
    if (!s) return run_model_end(m, NULL, err->code ? err->code : ELBOW_EXIT_INTERNAL);
    /* the energies, elevation and reactions only on the steps that are recorded or drawn
     * (sim_measure_derived before each reader below): the trajectory is the same */
    s->lazy_readout = 1;
    /* frames: PNG files with --frames (render.enabled), a video with --video (render.video);
     * the video's frames go straight to ffmpeg, as raw pixels, and become PNG files only when
     * they are asked for too, or when ffmpeg cannot be started (as before the pipe existed: the
     * PNG frames are kept and the warning says how to assemble them) */
    int want_png = opt->write_output && (m->render.enabled || opt->frames);
    int want_video = opt->write_output && (m->render.video || opt->video);
    int want_frames = want_png || want_video;
    char ffmpeg[4096];
    int png_expected = want_png || (want_video && !render_video_ffmpeg(ffmpeg, sizeof ffmpeg));
    if (opt->write_output) {
        /* what the run will write; refused if it cannot fit (unless --allow-large) */
        OutputEstimate est;
        output_estimate(m, png_expected, &est);
        if (!opt->quiet && (est.total_bytes > 100e6 || est.frames > 10000))
            fprintf(stderr, "elbowsim: this run will write about %.4g MB: %ld steps, %ld CSV rows x %d columns (%.4g MB), "
                            "%ld frames (%.4g MB)\n",
                    est.total_bytes / 1e6, est.steps, est.rows, est.columns, est.csv_bytes / 1e6, est.frames,
                    est.frame_bytes / 1e6);
        if (!opt->allow_large && output_check_space(m->output.root, &est, err)) return run_model_end(m, s, err->code);
    }
    /* from here on a signal is a flag: the folder is written and marked interrupted */
    elbow_interrupt_set_loading(0);
    if (run_interrupted())
        return run_model_end(m, s, elbow_fail(err, ELBOW_EXIT_INTERRUPTED, "interrupted by signal while loading; nothing was written"));
    RunOutput out;
    memset(&out, 0, sizeof out);
    if (opt->write_output && output_open(&out, m, opt->force, err)) return run_model_end(m, s, err->code);
    /* frames: the renderer reads the model and the state, one frame every 1/fps s */
    Renderer *rd = NULL;
    FrameWriter *fw = NULL; /* PNG encoding on RUN_FRAME_THREADS threads, overlapping the drawing */
    VideoPipe *vp = NULL;   /* ffmpeg reading the frames' pixels from a pipe */
    int video_from_png = 0; /* no pipe (ffmpeg missing or not started): frames.mp4 from the PNGs */
    char frames_dir[ELBOW_PATH_MAX + 200] = "";
    char mp4[ELBOW_PATH_MAX + 240] = "";
    char video_warning[sizeof err->msg] = "";
    if (want_frames) {
        snprintf(frames_dir, sizeof frames_dir, "%s/frames", out.folder.tmp_dir);
        snprintf(mp4, sizeof mp4, "%s/frames.mp4", out.folder.tmp_dir);
        if (png_expected) run_set_render_threads(RUN_FRAME_THREADS);
        rd = render_create(m, &m->render, err);
        if (rd && want_video) {
            ElbowError verr = {0, ""};
            vp = render_video_open(render_width(rd), render_height(rd), m->render.fps, mp4, &verr);
            if (!vp && verr.code == ELBOW_EXIT_OUTPUT) {
                elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s", verr.msg);
            } else if (!vp) { /* the PNG frames are written, and assembled after the run as before */
                want_png = 1;
                video_from_png = 1;
            }
        }
        if (rd && want_png && !err->code)
            fw = frame_writer_create(render_width(rd), render_height(rd), RUN_FRAME_THREADS, 2 * RUN_FRAME_THREADS, err);
        if (!rd || err->code || (want_png && (!fw || mkdir(frames_dir, 0777)))) {
            if (rd && !err->code) elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot create the frames folder: %s", frames_dir, strerror(errno));
            render_video_abort(vp);
            frame_writer_destroy(fw);
            render_destroy(rd);
            output_abort(&out);
            return run_model_end(m, s, err->code);
        }
    }
    long nframes = want_frames ? (long)floor(m->experiment.duration * m->render.fps + 1e-9) : 0;
    long frame = 0;
    res->setup_seconds = run_now_seconds() - t_setup;
    const ExperimentDef *x = &m->experiment;
    long nsteps = (long)llround(x->duration / x->timestep);
    int every = m->output.record_every;
    Progress pg = {0};
    pg.on = !opt->quiet || opt->progress_label;
    pg.tty = isatty(STDERR_FILENO);
    pg.interval = pg.tty && !getenv("ELBOW_PROGRESS_INTERVAL_S") ? 0.5 : progress_interval();
    pg.label = opt->progress_label;
    double t0 = run_now_seconds();
    pg.next = t0 + pg.interval;
    double next_sync = 1.0; /* [s] simulated: the CSV is flushed and checked every simulated second */
    RunStatus status = RUN_COMPLETE;
    char message[600] = "";
    res->min_flexion = res->max_flexion = s->flexion;
    res->min_pronation = res->max_pronation = s->pronation;
    for (int i = 0; i < m->nmuscles && i < RUN_MAX_REPORTED_MUSCLES; i++) res->peak_tension[i] = s->muscle[i].tension;
    int write_failed = opt->write_output && output_row(&out, s) != 0;
    for (long k = 0; k < nsteps && !write_failed; k++) {
        /* frames due at this time (frame j shows t = j / fps, j < duration x fps) */
        /* (once ffmpeg has failed with no PNG asked for, nothing is drawn any more) */
        while (frame < nframes && (fw || vp) && s->time + 0.5 * x->timestep >= (double)frame / m->render.fps) {
            char path[ELBOW_PATH_MAX + 240];
            snprintf(path, sizeof path, "%s/frame_%06ld.png", frames_dir, frame + 1);
            sim_measure_derived(s);
            /* drawn here; encoded and written by the writer's threads, and/or given to ffmpeg */
            if (render_draw(rd, m, s, err)) break;
            if (fw && frame_writer_submit(fw, render_pixels(rd), path)) {
                frame_writer_finish(fw, err);
                break;
            }
            if (vp && render_video_write(vp, render_pixels(rd)) && !run_interrupted()) {
                /* ffmpeg stopped: no video, a warning, and the run goes on (as when assembling
                 * the video failed); on a signal the run stops below and ffmpeg is stopped */
                ElbowError verr = {0, ""};
                render_video_finish(vp, &verr);
                vp = NULL;
                snprintf(video_warning, sizeof video_warning, "%s", verr.msg);
            }
            frame++;
            struct stat st;
            if (pg.on && fw && stat(path, &st) == 0) pg.frame_bytes += (double)st.st_size;
            if (run_interrupted()) break;
        }
        if (err->code) {
            status = RUN_FAILED;
            snprintf(message, sizeof message, "rendering failed: %.500s", err->msg);
            break;
        }
        if (run_interrupted()) {
            status = RUN_INTERRUPTED;
            snprintf(message, sizeof message, "interrupted by signal at t = %.6f s (step %ld of %ld)",
                     s->time, s->step, nsteps);
            break;
        }
        if (sim_step(s)) {
            status = RUN_FAILED;
            snprintf(message, sizeof message, "%s", s->fault_msg);
            sim_measure_derived(s);
            if (opt->write_output) output_row(&out, s); /* the faulty state, for diagnosis */
            break;
        }
        run_track(res, m, s);
        res->max_residual = fmax(res->max_residual, fmax(s->residual_eq3, fmax(s->residual_eq4, s->residual_eq5)));
        res->max_axial = fmax(res->max_axial, fabs(s->residual_eq6));
        if (opt->write_output && (s->step % every == 0 || k + 1 == nsteps)) {
            sim_measure_derived(s);
            if (output_row(&out, s)) write_failed = 1;
        }
        if (opt->write_output && s->time >= next_sync) {
            if (output_sync(&out, err)) write_failed = 1;
            next_sync = floor(s->time) + 1.0;
        }
        if (pg.on && ((k & 1023) == 0 || frame < nframes)) {
            double now = run_now_seconds();
            if (now >= pg.next) {
                progress(&pg, s, x->duration, t0, frame, nframes, out.csv ? (double)ftello(out.csv) : 0.0);
                pg.next = now + pg.interval;
            }
        }
    }
    if (write_failed) {
        output_sync(&out, err); /* names the file and the reason */
        size_t len = strlen(err->msg);
        snprintf(err->msg + len, sizeof err->msg - len, " (the run stopped at t = %.3f s of %.3f s)", s->time, x->duration);
        status = RUN_FAILED;
        snprintf(message, sizeof message, "%.590s", err->msg);
    }
    if (pg.drawn) fprintf(stderr, "\r%110s\r", "");
    sim_measure_derived(s); /* the final state for the summary and metadata */
    /* the frames still being encoded */
    if (fw && frame_writer_finish(fw, err) && status != RUN_FAILED) {
        status = RUN_FAILED;
        snprintf(message, sizeof message, "rendering failed: %.500s", err->msg);
    }
    /* the run's wall time (metadata run_wall_s): the steps, the rows and every PNG frame written
     * (taken after the writer's threads have finished the last ones); not the video's finishing,
     * the CSV's close or the figures */
    res->wall_seconds = run_now_seconds() - t0;
    int png_written = fw != NULL && frame > 0; /* frames/ holds the frames */
    frame_writer_destroy(fw);
    fw = NULL;
    res->frames = frame;
    render_destroy(rd);
    if (opt->write_output && output_close_csv(&out, err) && status != RUN_FAILED) {
        status = RUN_FAILED;
        snprintf(message, sizeof message, "%.590s", err->msg);
    }
    /* figures next to the CSV (also for failed or interrupted runs: they show why), made
     * before the folder is placed so that a signal while plotting marks it interrupted */
    if (opt->write_output && opt->plots && !plot_available() && !opt->quiet)
        fprintf(stderr, "elbowsim: warning: this elbowsim was built without plotting (-DELBOW_WITH_PLOT=OFF): "
                        "the run has no figures\n");
    int has_csv = (m->output.formats & (1u << OUTPUT_FORMAT_CSV)) != 0; /* the figures read it */
    if (opt->write_output && opt->plots && plot_available() && !has_csv && !opt->quiet)
        fprintf(stderr, "elbowsim: note: no figures: they are drawn from timeseries.csv, and output.format has no csv\n");
    if (opt->write_output && opt->plots && plot_available() && has_csv && !write_failed && err->code != ELBOW_EXIT_OUTPUT) {
        ElbowError perr = {0, ""};
        double started = stage_begin(&pg, "plotting the figures");
        int prc = plot_run(out.folder.tmp_dir, &perr);
        if (!prc) stage_end(&pg, "plotting the figures", started);
        if (prc == ELBOW_EXIT_INTERRUPTED) {
            status = RUN_INTERRUPTED;
            snprintf(message, sizeof message, "interrupted by signal while plotting");
        } else if (prc) {
            /* the CSV was just written by this run, so a figure that fails is a write failure */
            status = RUN_FAILED;
            elbow_fail(err, ELBOW_EXIT_OUTPUT, "plots: %s", perr.msg);
            snprintf(message, sizeof message, "%.590s", err->msg);
        }
    }
    int video_made = 0;
    if (vp && status != RUN_COMPLETE) { /* a failed or interrupted run has no video, as before */
        render_video_abort(vp);
        vp = NULL;
    }
    if ((vp || video_from_png) && status == RUN_COMPLETE) {
        ElbowError verr = {0, ""};
        char what[96];
        if (vp) snprintf(what, sizeof what, "finishing frames.mp4 (%ld frames piped to ffmpeg)", frame);
        else snprintf(what, sizeof what, "assembling frames.mp4 from %ld frames with ffmpeg", frame);
        double started = stage_begin(&pg, what);
        int vrc = vp ? render_video_finish(vp, &verr) : render_assemble_video(frames_dir, m->render.fps, mp4, &verr);
        vp = NULL;
        video_made = vrc == 0;
        if (!vrc) stage_end(&pg, what, started);
        if (vrc == ELBOW_EXIT_INTERRUPTED) {
            status = RUN_INTERRUPTED;
            snprintf(message, sizeof message, "interrupted by signal while assembling the video");
        } else if (vrc == ELBOW_EXIT_OUTPUT) { /* the video could not be put in place */
            status = RUN_FAILED;
            elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s", verr.msg);
            snprintf(message, sizeof message, "%.590s", err->msg);
        } else if (vrc) {
            /* printed once the folder is placed, naming the frames where they are then */
            snprintf(video_warning, sizeof video_warning, "%s", verr.msg);
        }
    }
    if (video_warning[0]) {
        size_t len = strlen(video_warning);
        snprintf(video_warning + len, sizeof video_warning - len, "%s",
                 png_written ? " (the PNG frames are kept)"
                             : " (no PNG frames were written: only the video was asked for; --frames keeps them too)");
    }
    res->steps = s->step;
    res->sim_time = s->time;
    res->final_flexion = s->flexion;
    res->final_pronation = s->pronation;
    res->final_elevation = s->forearm_elevation;
    res->final_flexion_rate = s->flexion_rate;
    for (int i = 0; i < m->nmuscles && i < RUN_MAX_REPORTED_MUSCLES; i++) res->final_tension[i] = s->muscle[i].tension;
    if (opt->write_output) {
        char *summary = run_summary_yaml(res, m, s);
        RunSummary sum = {status, message, res->wall_seconds, res->setup_seconds, s->step, frame, summary, png_written, video_made};
        output_finish(&out, m, s, &sum, opt->force, err);
        free(summary);
        snprintf(res->out_dir, sizeof res->out_dir, "%s", out.folder.done_dir);
        /* messages name the files where they are now, not in the renamed temporary folder */
        output_folder_retarget(&out.folder, err->msg, sizeof err->msg);
        output_folder_retarget(&out.folder, message, sizeof message);
        output_folder_retarget(&out.folder, video_warning, sizeof video_warning);
    }
    if (video_warning[0] && opt->defer_warnings) snprintf(res->video_warning, sizeof res->video_warning, "%s", video_warning);
    else if (video_warning[0]) fprintf(stderr, "elbowsim: warning: no video: %s\n", video_warning);
    if (err->code == 0) {
        if (status == RUN_FAILED) elbow_fail(err, ELBOW_EXIT_SIM_FAULT, "simulation failed: %s", message);
        else if (status == RUN_INTERRUPTED) elbow_fail(err, ELBOW_EXIT_INTERRUPTED, "%s", message);
    }
    if (!opt->quiet && err->code == 0) {
        printf("elbowsim: %s: %ld steps, %.3f s simulated in %.3f s wall (%.0f steps/s)\n",
               opt->scene_path, s->step, s->time, res->wall_seconds,
               res->wall_seconds > 0 ? (double)s->step / res->wall_seconds : 0.0);
        printf("  final flexion %.2f deg, pronation %.2f deg; worst joint gap %.2g m, ulna axial %.2g rad\n",
               RAD2DEG(s->flexion), RAD2DEG(s->pronation), res->max_residual, res->max_axial);
        if (res->out_dir[0])
            printf("  outputs: %s/ (%s%s%sscene.resolved.yaml, metadata.yaml%s%s%s%s)\n", res->out_dir,
                   has_csv ? "timeseries.csv, " : "",
                   m->output.formats & (1u << OUTPUT_FORMAT_HDF5) ? "timeseries.h5, " : "",
                   m->output.formats & OUTPUT_FORMAT_BIT(OUTPUT_FORMAT_STO) ? "timeseries.sto, " : "",
                   opt->plots && has_csv ? ", *.png plots" : "", png_written ? ", frames/" : "",
                   video_made ? ", frames.mp4" : "", opt->report ? ", report.html" : "");
        fflush(stdout);
        if (png_written) printf("  frames: %ld PNG files in %s/frames/\n", frame, res->out_dir);
        if (video_made) printf("  video: %ld frames in %s/frames.mp4\n", frame, res->out_dir);
    }
    return run_model_end(m, s, err->code);
}
