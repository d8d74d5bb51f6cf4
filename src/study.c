/* inverse-dynamics and static-opt commands (study.h): motion files in, run folders out. */
#include "study.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "invdyn.h"
#include "output.h"
#include "plot.h"
#include "run.h"
#include "sim.h"
#include "staticopt.h"
#include "vec3.h"

/* ------------------------------------------------------------------- motion --- */

void motion_free(Motion *mo) {
    free(mo->time);
    free(mo->flexion);
    free(mo->pronation);
    memset(mo, 0, sizeof *mo);
}

static int name_in(const char *s, const char *const *names) {
    for (int i = 0; names[i]; i++)
        if (!strcasecmp(s, names[i])) return 1;
    return 0;
}

static int motion_push(Motion *mo, int *cap, double t, double f, double p) {
    if (mo->n == *cap) {
        int nc = *cap ? 2 * *cap : 256;
        double *a = realloc(mo->time, (size_t)nc * sizeof *a);
        if (!a) return -1;
        mo->time = a;
        a = realloc(mo->flexion, (size_t)nc * sizeof *a);
        if (!a) return -1;
        mo->flexion = a;
        a = realloc(mo->pronation, (size_t)nc * sizeof *a);
        if (!a) return -1;
        mo->pronation = a;
        *cap = nc;
    }
    mo->time[mo->n] = t;
    mo->flexion[mo->n] = f;
    mo->pronation[mo->n] = p;
    mo->n++;
    return 0;
}

int motion_read(const char *path, Motion *mo, ElbowError *err) {
    static const char *const TIME[] = {"time", "time_s", NULL};
    static const char *const FLEX[] = {"flexion", "flexion_deg", "elbow_flexion", "r_elbow_flex", "elbow_flex", NULL};
    static const char *const PRON[] = {"pronation", "pronation_deg", "pro_sup", "r_pro_sup", "elbow_pronation", NULL};
    memset(mo, 0, sizeof *mo);
    size_t len = strlen(path);
    int storage = len > 4 && (!strcasecmp(path + len - 4, ".mot") || !strcasecmp(path + len - 4, ".sto"));
    FILE *f = fopen(path, "r");
    if (!f) return elbow_fail(err, ELBOW_EXIT_USAGE, "%s: cannot open motion file: %s", path, strerror(errno));
    char line[8192];
    int lineno = 0, degrees = 1, ok_header = !storage, cap = 0, rc = 0;
    int jt = -1, jf = -1, jp = -1, ncols = 0;
    /* OpenSim header: up to endheader */
    while (storage && fgets(line, sizeof line, f)) {
        lineno++;
        line[strcspn(line, "\r\n")] = '\0';
        if (!strncasecmp(line, "inDegrees=", 10)) degrees = !strncasecmp(line + 10, "yes", 3);
        if (!strcasecmp(line, "endheader")) {
            ok_header = 1;
            break;
        }
    }
    if (!ok_header) {
        fclose(f);
        return elbow_fail(err, ELBOW_EXIT_USAGE, "%s:%d: no 'endheader' line (an OpenSim .mot/.sto header ends with it)",
                          path, lineno);
    }
    /* column labels */
    if (!fgets(line, sizeof line, f)) {
        fclose(f);
        return elbow_fail(err, ELBOW_EXIT_USAGE, "%s:%d: no column labels", path, lineno + 1);
    }
    lineno++;
    line[strcspn(line, "\r\n")] = '\0';
    const char *sep = storage ? "\t " : ",";
    for (char *save = NULL, *tok = strtok_r(line, sep, &save); tok; tok = strtok_r(NULL, sep, &save), ncols++) {
        while (*tok == ' ') tok++;
        if (jt < 0 && name_in(tok, TIME)) jt = ncols;
        else if (jf < 0 && name_in(tok, FLEX)) jf = ncols;
        else if (jp < 0 && name_in(tok, PRON)) jp = ncols;
    }
    if (jt < 0 || jf < 0) {
        fclose(f);
        return elbow_fail(err, ELBOW_EXIT_USAGE, "%s:%d: the column labels need %s and a flexion column (%s%s)", path,
                          lineno, "time", storage ? "flexion, elbow_flexion, r_elbow_flex, ..." : "flexion_deg",
                          storage ? "" : "; and pronation_deg, optional");
    }
    mo->has_pronation = jp >= 0;
    double scale = degrees ? ELBOW_PI / 180.0 : 1.0;
    while (!rc && fgets(line, sizeof line, f)) {
        lineno++;
        line[strcspn(line, "\r\n")] = '\0';
        if (!line[0]) continue;
        double v[3] = {NAN, NAN, NAN};
        int c = 0;
        char *save = NULL;
        for (char *tok = strtok_r(line, sep, &save); tok; tok = strtok_r(NULL, sep, &save), c++) {
            char *end;
            double x = strtod(tok, &end);
            while (*end == ' ') end++;
            if (end == tok || *end || !isfinite(x)) {
                if (c == jt || c == jf || c == jp)
                    rc = elbow_fail(err, ELBOW_EXIT_USAGE, "%s:%d: column %d: '%s' is not a finite number", path,
                                    lineno, c + 1, tok);
                continue;
            }
            if (c == jt) v[0] = x;
            else if (c == jf) v[1] = x * scale;
            else if (c == jp) v[2] = x * scale;
        }
        if (rc) break;
        if (isnan(v[0]) || isnan(v[1]) || (jp >= 0 && isnan(v[2]))) {
            rc = elbow_fail(err, ELBOW_EXIT_USAGE, "%s:%d: expected %d columns, found %d", path, lineno, ncols, c);
            break;
        }
        if (mo->n && !(v[0] > mo->time[mo->n - 1])) {
            rc = elbow_fail(err, ELBOW_EXIT_USAGE, "%s:%d: time %.9g s does not increase (previous %.9g s)", path, lineno,
                            v[0], mo->time[mo->n - 1]);
            break;
        }
        if (motion_push(mo, &cap, v[0], v[1], v[2])) rc = elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    }
    fclose(f);
    if (!rc && mo->n < 3) rc = elbow_fail(err, ELBOW_EXIT_USAGE, "%s: %d samples: at least 3 are needed to differentiate", path, mo->n);
    if (rc) motion_free(mo);
    return rc;
}

/* ------------------------------------------------------------ shared parts --- */

/* the motion of o (file or pose), filtered and differentiated: q, qd, qdd [2][n] */
typedef struct {
    int n;
    double *t, *q[2], *qd[2], *qdd[2];
    int filtered;
} Kinematics;

static void kin_free(Kinematics *k) {
    free(k->t);
    for (int j = 0; j < 2; j++) free(k->q[j]), free(k->qd[j]), free(k->qdd[j]);
    memset(k, 0, sizeof *k);
}

static int kin_make(const StudyOptions *o, const ElbowModel *m, Kinematics *k, ElbowError *err) {
    memset(k, 0, sizeof *k);
    Motion mo = {0};
    if (o->motion) {
        if (motion_read(o->motion, &mo, err)) return err->code;
    } else {
        double f = o->has_pose ? o->pose[0] : m->experiment.initial_flexion;
        double p = o->has_pose ? o->pose[1] : m->experiment.initial_pronation;
        int cap = 0;
        if (motion_push(&mo, &cap, 0.0, f, p)) return elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
        mo.has_pronation = 1;
    }
    int n = mo.n;
    k->n = n;
    k->t = malloc((size_t)n * sizeof *k->t);
    double *work = malloc((size_t)(3 * n + 3) * sizeof *work);
    for (int j = 0; j < 2; j++) {
        k->q[j] = malloc((size_t)n * sizeof(double));
        k->qd[j] = calloc((size_t)n, sizeof(double));
        k->qdd[j] = calloc((size_t)n, sizeof(double));
    }
    if (!k->t || !work || !k->q[0] || !k->q[1] || !k->qd[0] || !k->qd[1] || !k->qdd[0] || !k->qdd[1]) {
        free(work);
        motion_free(&mo);
        kin_free(k);
        return elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    }
    for (int i = 0; i < n; i++) {
        k->t[i] = mo.time[i];
        k->q[0][i] = mo.flexion[i];
        k->q[1][i] = mo.has_pronation ? mo.pronation[i] : m->experiment.initial_pronation;
    }
    motion_free(&mo);
    if (n >= 3) {
        double fs = (n - 1) / (k->t[n - 1] - k->t[0]);
        if (o->cutoff_hz > 0) {
            for (int j = 0; j < 2; j++)
                if (invdyn_lowpass(k->q[j], n, fs, o->cutoff_hz, work)) {
                    free(work);
                    kin_free(k);
                    return elbow_fail(err, ELBOW_EXIT_USAGE,
                                      "--cutoff %.4g Hz must lie below half the motion's mean sampling rate (%.4g Hz)",
                                      o->cutoff_hz, 0.5 * fs);
                }
            k->filtered = 1;
        }
        for (int j = 0; j < 2; j++) invdyn_derivatives(k->t, k->q[j], n, k->qd[j], k->qdd[j]);
    }
    free(work);
    return 0;
}

static void filter_note(FILE *f, const char *lead, const StudyOptions *o, const Kinematics *k) {
    if (k->filtered)
        fprintf(f, "%smotion low-passed: 2nd-order Butterworth forward and backward (zero lag, 4th order), cut-off %.4g Hz "
                   "per pass; derivatives by three-point differences\n",
                lead, o->cutoff_hz);
    else fprintf(f, "%smotion not filtered; derivatives by three-point differences\n", lead);
}

/* the reaction columns, named as output.c names them: the hinge formulation's elbow hinge
 * carries the humeroulnar and humeroradial load together, its radius pivot replaces the DRUJ,
 * and its humeroradial columns are NaN (reactions.h) */
static void reaction_header(FILE *f, const ElbowModel *m) {
    int hinge = m->elbow.humeroulnar == HUMEROULNAR_HINGE;
    const char *hu = hinge ? "elbow_hinge" : "humeroulnar", *dr = hinge ? "radius_pivot" : "druj";
    fprintf(f, "%s_force_N,%s_compression_N,humeroradial_force_N,humeroradial_compression_N,%s_force_N,"
               "ulna_axial_moment_Nm,humeroradial_share",
            hu, hu, dr);
}

static void write_reactions(FILE *f, const ElbowReactions *r) {
    fprintf(f, ",%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.6g", r->humeroulnar.magnitude, r->humeroulnar.compression,
            r->humeroradial.magnitude, r->humeroradial.compression, r->druj.magnitude, r->ulna_axial_moment,
            r->humeroradial_share);
}

/* an OpenSim Storage file: name, version, nRows, nColumns, inDegrees, free text, endheader */
static FILE *sto_open(const char *dir, const char *file, const char *name, int rows, int cols, char *path, size_t cap) {
    snprintf(path, cap, "%s/%s", dir, file);
    FILE *f = output_fopen_new(path);
    if (!f) return NULL;
    fprintf(f, "%s\nversion=1\nnRows=%d\nnColumns=%d\ninDegrees=no\n", name, rows, cols);
    return f;
}

/* opens <root>/<name>_<suffix>/ */
static int open_folder(const ElbowModel *m, const char *suffix, int force, RunFolder *fold, ElbowError *err) {
    char name[256];
    snprintf(name, sizeof name, "%.200s_%s", m->output.name, suffix);
    return output_folder_open(fold, m->output.root, name, "run", force, err);
}

static int close_folder(RunFolder *fold, int rc, const char *body, int force, ElbowError *err) {
    RunStatus status = rc ? RUN_FAILED : RUN_COMPLETE;
    if (output_write_metadata(fold->tmp_dir, "run", status, body, rc ? NULL : err) && !rc) {
        rc = err->code;
        output_write_metadata(fold->tmp_dir, "run", RUN_FAILED, body, NULL);
        status = RUN_FAILED;
    }
    int prc = output_folder_place(fold, status, force, rc ? NULL : err);
    return rc ? rc : prc;
}

/* ------------------------------------------------------- inverse dynamics --- */

int study_inverse_dynamics(const StudyOptions *o, ElbowError *err) {
    ElbowModel *m = calloc(1, sizeof *m);
    if (!m) return elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    int rc = run_load_model(o->scene, o->overrides, o->noverrides, m, err);
    Kinematics k = {0};
    SimState *s = NULL;
    if (!rc) rc = kin_make(o, m, &k, err);
    if (!rc && !(s = sim_create(m, err))) rc = err->code ? err->code : ELBOW_EXIT_INTERNAL;
    double (*tau)[2] = NULL;
    ElbowReactions *rx = NULL;
    if (!rc) {
        invdyn_prepare(s);
        tau = malloc((size_t)k.n * sizeof *tau);
        rx = malloc((size_t)k.n * sizeof *rx);
        if (!tau || !rx) rc = elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    }
    for (int i = 0; !rc && i < k.n; i++) {
        double q[2] = {k.q[0][i], k.q[1][i]}, qd[2] = {k.qd[0][i], k.qd[1][i]}, qdd[2] = {k.qdd[0][i], k.qdd[1][i]};
        rc = invdyn_frame(s, k.t[i], q, qd, qdd, o->passive, NULL, tau[i], &rx[i], err);
    }
    RunFolder fold;
    if (!rc) rc = open_folder(m, "inverse_dynamics", o->force, &fold, err);
    if (!rc) {
        char path[ELBOW_PATH_MAX + 400];
        snprintf(path, sizeof path, "%s/inverse_dynamics.csv", fold.tmp_dir);
        FILE *f = output_fopen_new(path);
        if (!f) rc = elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot create: %s", path, strerror(errno));
        else {
            filter_note(f, "# ", o, &k);
            fprintf(f, "# net moments through ODE (src/invdyn.h): gravity, loads%s\n",
                    o->passive ? ", passive muscle forces and joint damping included" : "");
            fprintf(f, "time_s,flexion_deg,pronation_deg,flexion_rate_deg_s,pronation_rate_deg_s,flexion_acc_deg_s2,"
                       "pronation_acc_deg_s2,flexion_moment_Nm,pronation_moment_Nm,");
            reaction_header(f, m);
            fputc('\n', f);
            for (int i = 0; i < k.n; i++) {
                fprintf(f, "%.6f,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g,%.9g", k.t[i], RAD2DEG(k.q[0][i]), RAD2DEG(k.q[1][i]),
                        RAD2DEG(k.qd[0][i]), RAD2DEG(k.qd[1][i]), RAD2DEG(k.qdd[0][i]), RAD2DEG(k.qdd[1][i]), tau[i][0],
                        tau[i][1]);
                write_reactions(f, &rx[i]);
                fputc('\n', f);
            }
            rc = output_fclose_checked(f, path, err);
        }
        if (!rc) {
            FILE *g = sto_open(fold.tmp_dir, "inverse_dynamics.sto", "Inverse Dynamics Generalized Forces", k.n, 3, path,
                               sizeof path);
            if (!g) rc = elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot create: %s", path, strerror(errno));
            else {
                filter_note(g, "", o, &k);
                fputs("endheader\ntime\tflexion_moment\tpronation_moment\n", g);
                for (int i = 0; i < k.n; i++) fprintf(g, "%.6f\t%.9g\t%.9g\n", k.t[i], tau[i][0], tau[i][1]);
                rc = output_fclose_checked(g, path, err);
            }
        }
        char body[1024];
        snprintf(body, sizeof body,
                 "command: inverse-dynamics\nframes: %d\ncutoff_hz: %.6g\npassive: %s\nfiles:\n  table: "
                 "inverse_dynamics.csv\n  storage: inverse_dynamics.sto\n",
                 k.n, k.filtered ? o->cutoff_hz : -1.0, o->passive ? "true" : "false");
        rc = close_folder(&fold, rc, body, o->force, err);
        if (!rc && !o->quiet) printf("elbowsim: inverse dynamics of %d frames: %s/\n", k.n, fold.done_dir);
    }
    free(tau);
    free(rx);
    kin_free(&k);
    sim_destroy(s);
    model_free(m);
    free(m);
    return rc;
}

/* ------------------------------------------------------ static optimisation --- */

typedef struct {
    double tau[2];
    StaticOptResult r;
    ElbowReactions rx;
    double ms;           /* [ms] wall time of the solve */
} SOFrame;

/* solves frame i of k for model m on state s (prepared); a0: previous activations or NULL */
static int so_frame(SimState *s, const Kinematics *k, int i, double p, const double *a0, SOFrame *fr, ElbowError *err) {
    const ElbowModel *m = s->model;
    int n = m->nmuscles;
    double q[2] = {k->q[0][i], k->q[1][i]}, qd[2] = {k->qd[0][i], k->qd[1][i]}, qdd[2] = {k->qdd[0][i], k->qdd[1][i]};
    if (invdyn_frame(s, k->t[i], q, qd, qdd, 0, NULL, fr->tau, NULL, err)) return err->code;
    sim_set_coordinates(s, q[0], q[1], qd[0], qd[1]);
    double act[STATICOPT_MAX_MUSCLES], pas[STATICOPT_MAX_MUSCLES], r0[STATICOPT_MAX_MUSCLES], r1[STATICOPT_MAX_MUSCLES],
        lo[STATICOPT_MAX_MUSCLES];
    if (n > STATICOPT_MAX_MUSCLES)
        return elbow_fail(err, ELBOW_EXIT_SCENE, "static optimisation: %d muscles (at most %d)", n, STATICOPT_MAX_MUSCLES);
    for (int j = 0; j < n; j++) {
        path_update(s, j);
        muscle_capacity(s, j, &act[j], &pas[j]);
        r0[j] = s->muscle[j].moment_arm[0];
        r1[j] = s->muscle[j].moment_arm[1];
        /* hill-flv never activates below its min_activation: the lower bound */
        lo[j] = m->muscles[j].law == MUSCLE_HILL_FLV ? m->muscles[j].hill_flv.min_activation : 0.0;
    }
    StaticOptProblem P = {n, p, act, pas, {r0, r1}, lo, {fr->tau[0], fr->tau[1]}};
    double t0 = run_now_seconds();
    if (staticopt_solve(&P, a0, &fr->r, err)) return err->code;
    fr->ms = 1e3 * (run_now_seconds() - t0);
    /* the joint reactions with these muscle forces: what remains of the net moment is the
     * reserves' */
    double left[2];
    if (invdyn_frame(s, k->t[i], q, qd, qdd, 0, fr->r.force, left, &fr->rx, err)) return err->code;
    return 0;
}

int study_pose(SimState *s, const double q[2], double p, StaticOptResult *r, double tau[2], ElbowReactions *rx,
               ElbowError *err) {
    double t = 0, q0 = q[0], q1 = q[1], z[4] = {0, 0, 0, 0};
    Kinematics k = {1, &t, {&q0, &q1}, {&z[0], &z[1]}, {&z[2], &z[3]}, 0};
    SOFrame fr;
    memset(&fr, 0, sizeof fr);
    int rc = so_frame(s, &k, 0, p, NULL, &fr, err);
    if (rc) return rc;
    *r = fr.r;
    tau[0] = fr.tau[0], tau[1] = fr.tau[1];
    if (rx) *rx = fr.rx;
    return 0;
}

static int so_write_frames(const char *dir, const ElbowModel *m, const StudyOptions *o, const Kinematics *k,
                           const SOFrame *fr, ElbowError *err) {
    int n = m->nmuscles, rc = 0;
    char path[ELBOW_PATH_MAX + 400];
    snprintf(path, sizeof path, "%s/static_opt.csv", dir);
    FILE *f = output_fopen_new(path);
    if (!f) return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot create: %s", path, strerror(errno));
    filter_note(f, "# ", o, k);
    fprintf(f, "# static optimisation: minimise sum a^%.4g (NLopt SLSQP), muscle moments = net moments\n", o->exponent);
    fputs("time_s,flexion_deg,pronation_deg,flexion_moment_Nm,pronation_moment_Nm", f);
    for (int j = 0; j < n; j++) fprintf(f, ",%s_activation", m->muscles[j].name);
    for (int j = 0; j < n; j++) fprintf(f, ",%s_tension_N", m->muscles[j].name);
    fputs(",reserve_flexion_Nm,reserve_pronation_Nm,cost,", f);
    reaction_header(f, m);
    fputc('\n', f);
    for (int i = 0; i < k->n; i++) {
        fprintf(f, "%.6f,%.9g,%.9g,%.9g,%.9g", k->t[i], RAD2DEG(k->q[0][i]), RAD2DEG(k->q[1][i]), fr[i].tau[0],
                fr[i].tau[1]);
        for (int j = 0; j < n; j++) fprintf(f, ",%.6g", fr[i].r.activation[j]);
        for (int j = 0; j < n; j++) fprintf(f, ",%.9g", fr[i].r.force[j]);
        fprintf(f, ",%.9g,%.9g,%.6g", fr[i].r.reserve[0], fr[i].r.reserve[1], fr[i].r.cost);
        write_reactions(f, &fr[i].rx);
        fputc('\n', f);
    }
    if ((rc = output_fclose_checked(f, path, err))) return rc;
    for (int which = 0; which < 2; which++) {
        FILE *g = sto_open(dir, which ? "forces.sto" : "activations.sto",
                           which ? "Static Optimization Forces" : "Static Optimization Activations", k->n, n + 3, path,
                           sizeof path);
        if (!g) return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot create: %s", path, strerror(errno));
        filter_note(g, "", o, k);
        fputs("endheader\ntime", g);
        for (int j = 0; j < n; j++) fprintf(g, "\t%s", m->muscles[j].name);
        fputs("\treserve_flexion\treserve_pronation\n", g);
        for (int i = 0; i < k->n; i++) {
            fprintf(g, "%.6f", k->t[i]);
            for (int j = 0; j < n; j++) fprintf(g, "\t%.9g", which ? fr[i].r.force[j] : fr[i].r.activation[j]);
            fprintf(g, "\t%.9g\t%.9g\n", fr[i].r.reserve[0], fr[i].r.reserve[1]);
        }
        if ((rc = output_fclose_checked(g, path, err))) return rc;
    }
    return 0;
}

/* reserves: a line per frame where they acted, on stderr and in reserves.txt */
static int so_report_reserves(const char *dir, const char *label, const Kinematics *k, const SOFrame *fr, int quiet,
                              int *count, ElbowError *err) {
    int used = 0;
    for (int i = 0; i < k->n; i++) used += fr[i].r.used_reserve;
    *count = used;
    if (!used) return 0;
    char path[ELBOW_PATH_MAX + 400];
    snprintf(path, sizeof path, "%s/reserves.txt", dir);
    FILE *f = output_fopen_new(path);
    if (!f) return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot create: %s", path, strerror(errno));
    fprintf(f, "# the muscles could not give the net moments at these frames; reserve torques made up the rest\n");
    fprintf(f, "%s,time_s,reserve_flexion_Nm,reserve_pronation_Nm\n", label[0] ? "case" : "frame");
    for (int i = 0; i < k->n; i++) {
        if (!fr[i].r.used_reserve) continue;
        fprintf(f, "%s%d,%.6f,%.6g,%.6g\n", label, i, k->t[i], fr[i].r.reserve[0], fr[i].r.reserve[1]);
        if (!quiet)
            fprintf(stderr, "elbowsim: warning: %sframe %d (t = %.4g s): the muscles cannot give the moments; reserve "
                            "actuators gave %.4g N m flexion, %.4g N m pronation\n",
                    label, i, k->t[i], fr[i].r.reserve[0], fr[i].r.reserve[1]);
    }
    return output_fclose_checked(f, path, err);
}

static int so_one(const StudyOptions *o, const char *const *ov, int nov, const ElbowModel *shown, RunFolder *fold,
                  SOFrame **frames_out, Kinematics *k, ElbowModel **model_out, double *ms_per_frame, ElbowError *err) {
    (void)shown;
    (void)fold;
    ElbowModel *m = calloc(1, sizeof *m);
    if (!m) return elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    int rc = run_load_model(o->scene, ov, nov, m, err);
    SimState *s = NULL;
    SOFrame *fr = NULL;
    if (!rc) rc = kin_make(o, m, k, err);
    if (!rc && !(s = sim_create(m, err))) rc = err->code ? err->code : ELBOW_EXIT_INTERNAL;
    if (!rc) {
        invdyn_prepare(s);
        fr = calloc((size_t)k->n, sizeof *fr);
        if (!fr) rc = elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    }
    double total = 0;
    for (int i = 0; !rc && i < k->n; i++) {
        rc = so_frame(s, k, i, o->exponent, i ? fr[i - 1].r.activation : NULL, &fr[i], err);
        total += fr[i].ms;
    }
    if (k->n) *ms_per_frame = total / k->n;
    sim_destroy(s);
    if (rc) {
        free(fr);
        kin_free(k);
        model_free(m);
        free(m);
        return rc;
    }
    *frames_out = fr;
    *model_out = m;
    return 0;
}

int study_static_opt(const StudyOptions *o, ElbowError *err) {
    ElbowModel *top = calloc(1, sizeof *top);
    if (!top) return elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    int rc = run_load_model(o->scene, o->overrides, o->noverrides, top, err);
    if (rc) {
        model_free(top);
        free(top);
        return rc;
    }
    const SweepDef *sw = &top->sweep;
    /* static optimisation tabulates a one-key list of values (a hold per value) */
    if (sw->nkeys > 1 || (sw->nkeys == 1 && sw->keys[0].nvalues == 0)) {
        rc = elbow_fail(err, ELBOW_EXIT_SCENE,
                        "%s:%d:%d: sweep: static-opt solves one hold per value of a single listed key; this "
                        "design has %d key%s%s (run each case with --set instead)",
                        sw->file, sw->line, sw->col, sw->nkeys, sw->nkeys == 1 ? "" : "s",
                        sw->nkeys == 1 ? " and a range" : "");
        model_free(top);
        free(top);
        return rc;
    }
    const SweepKeyDef *sk = sw->nkeys ? &sw->keys[0] : NULL;
    int nvalues = sk ? sk->nvalues : 0;
    int ncases = nvalues ? nvalues : 1;
    RunFolder fold;
    rc = open_folder(top, "static_opt", o->force, &fold, err);
    if (rc) {
        model_free(top);
        free(top);
        return rc;
    }
    const char *leaf = sk ? strrchr(sk->key, '.') : NULL;
    leaf = leaf ? leaf + 1 : sk ? sk->key : "";
    FILE *table = NULL;
    char tpath[ELBOW_PATH_MAX + 300];
    int reserves_total = 0;
    double ms_sum = 0;
    long frames_total = 0;
    for (int c = 0; !rc && c < ncases; c++) {
        const char *ov[300];
        int nov = 0;
        char set_value[400];
        for (int j = 0; j < o->noverrides && nov < 290; j++) ov[nov++] = o->overrides[j];
        if (nvalues) {
            snprintf(set_value, sizeof set_value, "%s=%s", sk->key, sk->values[c]);
            ov[nov++] = "sweep=null";
            ov[nov++] = set_value;
        }
        SOFrame *fr = NULL;
        Kinematics k = {0};
        ElbowModel *m = NULL;
        double ms = 0;
        rc = so_one(o, ov, nov, top, &fold, &fr, &k, &m, &ms, err);
        if (rc) break;
        ms_sum += ms * k.n;
        frames_total += k.n;
        char sub[ELBOW_PATH_MAX + 300], label[96] = "";
        snprintf(sub, sizeof sub, "%s", fold.tmp_dir);
        if (nvalues) {
            snprintf(sub, sizeof sub, "%s/%.60s_%.60s", fold.tmp_dir, leaf, sk->values[c]);
            snprintf(label, sizeof label, "%.30s=%.30s ", leaf, sk->values[c]);
            if (output_mkdir_p(sub)) rc = elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot create: %s", sub, strerror(errno));
        }
        int used = 0;
        if (!rc) rc = so_write_frames(sub, m, o, &k, fr, err);
        if (!rc) rc = so_report_reserves(sub, label, &k, fr, o->quiet, &used, err);
        if (!rc && o->plots && k.n > 1) {
            ElbowError perr = {0, ""};
            if (plot_static_opt_files(sub, NULL, &perr)) fprintf(stderr, "elbowsim: warning: static-opt plots: %s\n", perr.msg);
        }
        reserves_total += used;
        /* the table over the cases: the first frame of each (a hold) */
        if (!rc && nvalues) {
            int n = m->nmuscles;
            if (!table) {
                snprintf(tpath, sizeof tpath, "%s/sweep.csv", fold.tmp_dir);
                table = output_fopen_new(tpath);
                if (!table) rc = elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot create: %s", tpath, strerror(errno));
                else {
                    fprintf(table, "%s,flexion_deg,pronation_deg,flexion_moment_Nm,pronation_moment_Nm", leaf);
                    for (int j = 0; j < n; j++) fprintf(table, ",%s_tension_N", m->muscles[j].name);
                    for (int j = 0; j < n; j++) fprintf(table, ",%s_activation", m->muscles[j].name);
                    int hinge = m->elbow.humeroulnar == HUMEROULNAR_HINGE;
                    const char *hu = hinge ? "elbow_hinge" : "humeroulnar", *dr = hinge ? "radius_pivot" : "druj";
                    fprintf(table,
                            ",reserve_flexion_Nm,reserve_pronation_Nm,%s_force_N,humeroradial_force_N,%s_force_N,"
                            "%s_compression_N,humeroradial_compression_N,humeroradial_share\n",
                            hu, dr, hu);
                }
            }
            if (table) {
                const SOFrame *f0 = &fr[0];
                fprintf(table, "%s,%.6f,%.6f,%.9g,%.9g", sk->values[c], RAD2DEG(k.q[0][0]), RAD2DEG(k.q[1][0]), f0->tau[0],
                        f0->tau[1]);
                for (int j = 0; j < n; j++) fprintf(table, ",%.6f", f0->r.force[j]);
                for (int j = 0; j < n; j++) fprintf(table, ",%.6f", f0->r.activation[j]);
                fprintf(table, ",%.6g,%.6g,%.6f,%.6f,%.6f,%.6f,%.6f,%.6f\n", f0->r.reserve[0], f0->r.reserve[1],
                        f0->rx.humeroulnar.magnitude, f0->rx.humeroradial.magnitude, f0->rx.druj.magnitude,
                        f0->rx.humeroulnar.compression, f0->rx.humeroradial.compression, f0->rx.humeroradial_share);
            }
        }
        if (!o->quiet) {
            if (nvalues) printf("elbowsim: %s = %s:", sk->key, sk->values[c]);
            else printf("elbowsim: static optimisation of %d frames:", k.n);
            printf(" flexion moment %.4g N m, cost %.4g, %.3f ms/frame%s\n", fr[0].tau[0], fr[0].r.cost, ms,
                   used ? " (reserves acted)" : "");
        }
        free(fr);
        kin_free(&k);
        model_free(m);
        free(m);
    }
    if (table) {
        int trc = output_fclose_checked(table, tpath, err);
        if (!rc) rc = trc;
    }
    if (!rc && table && o->plots) {
        ElbowError perr = {0, ""};
        if (plot_sweep(fold.tmp_dir, &perr)) fprintf(stderr, "elbowsim: warning: static-opt plots: %s\n", perr.msg);
    }
    char body[1024];
    {
        int maj = 0, min = 0, bug = 0;
        staticopt_version(&maj, &min, &bug);
        snprintf(body, sizeof body,
                 "command: static-opt\ncases: %d\nframes: %ld\nexponent: %.6g\nsolver: \"NLopt %d.%d.%d SLSQP\"\n"
                 "ms_per_frame: %.6g\nframes_with_reserves: %d\nfiles:\n  table: static_opt.csv (per case folder for a "
                 "sweep; sweep.csv over the cases)\n",
                 ncases, frames_total, o->exponent, maj, min, bug, frames_total ? ms_sum / frames_total : 0.0,
                 reserves_total);
    }
    rc = close_folder(&fold, rc, body, o->force, err);
    if (!rc && !o->quiet) printf("elbowsim: static optimisation: %s/\n", fold.done_dir);
    model_free(top);
    free(top);
    return rc;
}
