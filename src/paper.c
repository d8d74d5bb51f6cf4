/* The paper's section VI experiments, run in-process, against the paper's statements
 * (paper.h). */
#include "paper.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"
#include "run.h"
#include "sim.h"
#include "vec3.h"

const char *const paper_geometry_names[PAPER_GEOMETRY_COUNT] = {"anatomical", "paper"};

/* The ranges turn the paper's words into numbers: "about two centimetres" is 1.5-2.5 cm,
 * "approximately the same extent" within 30 %, "around 50 deg" 40-60 deg, "non-oscillating"
 * less than 2 deg above the final value, "back to its initial position" within 1 deg,
 * "zero tension" at most 0.25 N (the AnimatLab stimulus-tension curve leaves every muscle
 * 0.10 N at the resting potential), "just over one second" at most 1.5 s. */
const PaperCriterion paper_criteria[PAPER_NCRITERIA] = {
    [PAPER_BICEPS_SHORTENING] = {"biceps_shortening", "biceps shortening [cm]",
                                 "\"approximately two centimetres shorter\"", "VI.A, Fig. 17", 1.5, 2.5},
    [PAPER_TRICEPS_RATIO] = {"triceps_ratio", "triceps lengthening / biceps shortening",
                             "\"longer to approximately the same extent\"", "VI.A, Fig. 17", 0.7, 1.3},
    [PAPER_ELEVATION_AT_5S] = {"elevation_at_5s", "forearm above the horizontal at 5 s [deg]",
                               "\"reaches a state of equilibrium at around 50 deg\"", "VI.A, Fig. 18", 40, 60},
    [PAPER_OVERSHOOT] = {"overshoot", "overshoot: peak in 0-5 s minus the value at 5 s [deg]",
                         "\"non-oscillating\"", "VI.A, Fig. 18", -1e9, 2.0},
    [PAPER_ELEVATION_END] = {"elevation_end", "forearm above the horizontal at 12 s, absolute value [deg]",
                             "\"to its initial position in a bending of 90 deg\"", "VI.A, Fig. 18", 0, 1.0},
    [PAPER_TENSION_END] = {"tension_end", "largest muscle tension at 12 s [N]",
                           "\"the muscles go back to zero tension\"", "VI.A, Fig. 17", 0, 0.25},
    [PAPER_PT_DOMINANT] = {"pronator_teres_dominant", "pronator teres peak / largest other peak tension",
                           "\"the greatest contribution in tension is due to the pronator teres\"",
                           "VI.B, Fig. 20", 1.0, 1e9},
    [PAPER_BRD_PASSIVE] = {"brachioradialis_passive", "brachioradialis peak tension, no stimulus [N]",
                           "\"stretched and adopts a passive tension\"", "VI.B, Fig. 20", 0.05, 1e9},
    [PAPER_BICEPS_TRICEPS_LENGTH] = {"biceps_triceps_length", "largest biceps/triceps length change [mm]",
                                     "\"their length does not vary during the entire movement\"",
                                     "VI.B, Fig. 20", 0, 1.0},
    [PAPER_PRONATION_RETURN] = {"pronation_return", "from the impulse's end to within 1 deg of the start [s]",
                                "\"return to zero tension and the nominal length in just over one second\"",
                                "VI.B, Fig. 20", 0, 1.5},
};

static const char *const experiment_files[3] = {"biceps_impulse.yaml", "pronation.yaml", "combined.yaml"};

/* the model and state of one experiment of one geometry */
typedef struct {
    ElbowModel *model;
    SimState *sim;
    long nsteps;
} Experiment;

static void experiment_free(Experiment *e) {
    if (e->sim) sim_destroy(e->sim);
    if (e->model) {
        model_free(e->model);
        free(e->model);
    }
    memset(e, 0, sizeof *e);
}

static int experiment_open(const char *dir, int geometry, int which, Experiment *e, ElbowError *err) {
    char path[ELBOW_PATH_MAX];
    memset(e, 0, sizeof *e);
    int n = snprintf(path, sizeof path, "%s/%s%s", dir, geometry == PAPER_GEOMETRY_PAPER ? "paper_geometry/" : "",
                     experiment_files[which]);
    if (n < 0 || (size_t)n >= sizeof path) return elbow_fail(err, ELBOW_EXIT_USAGE, "scene folder name too long: %s", dir);
    e->model = calloc(1, sizeof *e->model);
    if (!e->model) return elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory loading %s", path);
    int rc = run_load_model(path, NULL, 0, e->model, err);
    if (rc) {
        free(e->model);
        e->model = NULL;
        return rc;
    }
    e->sim = sim_create(e->model, err);
    if (!e->sim) {
        experiment_free(e);
        return err->code ? err->code : ELBOW_EXIT_SCENE;
    }
    e->nsteps = (long)llround(e->model->experiment.duration / e->model->experiment.timestep);
    return 0;
}

static int find(const Experiment *e, const char *name, ElbowError *err) {
    int i = model_find_muscle(e->model, name);
    if (i < 0) elbow_fail(err, ELBOW_EXIT_SCENE, "%s: paper-report needs a muscle named '%s'", e->model->scene_path, name);
    return i;
}

static int step(Experiment *e, ElbowError *err) {
    if (sim_step(e->sim) == 0) return 0;
    return elbow_fail(err, ELBOW_EXIT_SIM_FAULT, "%s: %s", e->model->scene_path, e->sim->fault_msg);
}

/* VI.A: both biceps at 27 nA for 5 s from 90 deg, released */
static int run_biceps(const char *dir, int g, PaperGeometryResult *r, ElbowError *err) {
    Experiment e;
    int rc = experiment_open(dir, g, 0, &e, err);
    if (rc) return rc;
    int bi = find(&e, "biceps_radius", err), tri = find(&e, "triceps", err);
    if (bi < 0 || tri < 0) {
        experiment_free(&e);
        return ELBOW_EXIT_SCENE;
    }
    SimState *s = e.sim;
    double Lb0 = s->muscle[bi].length, Lt0 = s->muscle[tri].length, Lb_min = Lb0, Lt_max = Lt0;
    double elev_max = -1e9, elev_5 = NAN;
    for (long k = 0; k < e.nsteps; k++) {
        if ((rc = step(&e, err))) break;
        Lb_min = fmin(Lb_min, s->muscle[bi].length);
        Lt_max = fmax(Lt_max, s->muscle[tri].length);
        if (s->time <= 5.0 + 1e-9) {
            elev_max = fmax(elev_max, s->forearm_elevation);
            elev_5 = s->forearm_elevation;
        }
    }
    if (!rc) {
        double T_end = 0;
        for (int i = 0; i < e.model->nmuscles; i++) T_end = fmax(T_end, s->muscle[i].tension);
        r->value[PAPER_BICEPS_SHORTENING] = 100 * (Lb0 - Lb_min);
        r->value[PAPER_TRICEPS_RATIO] = (Lt_max - Lt0) / (Lb0 - Lb_min);
        r->value[PAPER_ELEVATION_AT_5S] = RAD2DEG(elev_5);
        r->value[PAPER_OVERSHOOT] = RAD2DEG(elev_max - elev_5);
        r->value[PAPER_ELEVATION_END] = fabs(RAD2DEG(s->forearm_elevation));
        r->value[PAPER_TENSION_END] = T_end;
    }
    experiment_free(&e);
    return rc;
}

/* VI.B: flexion locked at 90 deg, 32 nA on the pronator teres for 5 s */
static int run_pronation(const char *dir, int g, PaperGeometryResult *r, ElbowError *err) {
    Experiment e;
    int rc = experiment_open(dir, g, 1, &e, err);
    if (rc) return rc;
    int pt = find(&e, "pronator_teres", err), brd = find(&e, "brachioradialis", err);
    int watch[3] = {find(&e, "biceps_radius", err), find(&e, "biceps_ulna", err), find(&e, "triceps", err)};
    if (pt < 0 || brd < 0 || watch[0] < 0 || watch[1] < 0 || watch[2] < 0) {
        experiment_free(&e);
        return ELBOW_EXIT_SCENE;
    }
    SimState *s = e.sim;
    double L0[3], dL = 0, p0 = s->pronation, p_peak = 0, p_5 = 0, t_back = -1, t50 = -1, t10 = -1;
    double T_pt = 0, T_other = 0, T_brd = 0;
    for (int j = 0; j < 3; j++) L0[j] = s->muscle[watch[j]].length;
    /* every muscle's starting length, for "the nominal length"; the last time after the impulse
     * that some muscle was off it by more than 1 mm or above 0.25 N */
    double *Lstart = malloc((size_t)e.model->nmuscles * sizeof *Lstart), t_muscles_off = 5.0;
    if (!Lstart) {
        experiment_free(&e);
        return elbow_fail(err, ELBOW_EXIT_INTERNAL, "paper-report: out of memory");
    }
    for (int i = 0; i < e.model->nmuscles; i++) Lstart[i] = s->muscle[i].length;
    for (long k = 0; k < e.nsteps; k++) {
        if ((rc = step(&e, err))) break;
        double q = s->pronation - p0;
        for (int j = 0; j < 3; j++) dL = fmax(dL, fabs(s->muscle[watch[j]].length - L0[j]));
        p_peak = fmax(p_peak, q);
        T_pt = fmax(T_pt, s->muscle[pt].tension);
        T_brd = fmax(T_brd, s->muscle[brd].tension);
        for (int i = 0; i < e.model->nmuscles; i++)
            if (i != pt) T_other = fmax(T_other, s->muscle[i].tension);
        if (s->time <= 5.0 + 1e-9) p_5 = q;
        else {
            for (int i = 0; i < e.model->nmuscles; i++)
                if (fabs(s->muscle[i].length - Lstart[i]) > 1e-3 || s->muscle[i].tension > 0.25) {
                    t_muscles_off = s->time;
                    break;
                }
            if (t_back < 0 && fabs(q) < DEG2RAD(1)) t_back = s->time - 5.0;
            if (t50 < 0 && q < 0.5 * p_5) t50 = s->time;
            if (t10 < 0 && q < 0.1 * p_5) t10 = s->time;
        }
    }
    if (!rc) {
        r->value[PAPER_PT_DOMINANT] = T_other > 0 ? T_pt / T_other : 1e9;
        r->value[PAPER_BRD_PASSIVE] = T_brd;
        r->value[PAPER_BICEPS_TRICEPS_LENGTH] = 1000 * dL;
        /* not back within the run: the run's remaining time, reported as more than that */
        r->value[PAPER_PRONATION_RETURN] = t_back >= 0 ? t_back : INFINITY;
        r->pronation_peak_deg = RAD2DEG(p_peak);
        r->pronation_decay_s = t50 >= 0 && t10 >= 0 ? (t10 - t50) / log(5.0) : NAN;
        /* off at the last step: not back within the run */
        r->pronation_muscles_back_s = t_muscles_off >= s->time - 1e-9 ? INFINITY : t_muscles_off - 5.0;
    }
    free(Lstart);
    experiment_free(&e);
    return rc;
}

/* section VII: both biceps and the pronator teres together, elbow free */
static int run_combined(const char *dir, int g, PaperGeometryResult *r, ElbowError *err) {
    Experiment e;
    int rc = experiment_open(dir, g, 2, &e, err);
    if (rc) return rc;
    SimState *s = e.sim;
    r->combined_peak_flexion_deg = -1e9;
    r->combined_peak_pronation_deg = -1e9;
    r->combined_flexion_stop_s = r->combined_pronation_stop_s = -1;
    for (long k = 0; k < e.nsteps; k++) {
        if ((rc = step(&e, err))) break;
        if (RAD2DEG(s->flexion) > r->combined_peak_flexion_deg) {
            r->combined_peak_flexion_deg = RAD2DEG(s->flexion);
            r->combined_peak_flexion_s = s->time;
        }
        if (RAD2DEG(s->pronation) > r->combined_peak_pronation_deg) {
            r->combined_peak_pronation_deg = RAD2DEG(s->pronation);
            r->combined_peak_pronation_s = s->time;
        }
        /* the check stage marks a coordinate at or beyond a stop */
        if (r->combined_flexion_stop_s < 0 && s->at_stop[0]) r->combined_flexion_stop_s = s->time;
        if (r->combined_pronation_stop_s < 0 && s->at_stop[1]) r->combined_pronation_stop_s = s->time;
    }
    r->combined_end_flexion_deg = RAD2DEG(s->flexion);
    r->combined_end_pronation_deg = RAD2DEG(s->pronation);
    experiment_free(&e);
    return rc;
}

int paper_report_run(const char *scenes_dir, PaperReport *r, ElbowError *err) {
    memset(r, 0, sizeof *r);
    for (int g = 0; g < PAPER_GEOMETRY_COUNT; g++) {
        PaperGeometryResult *gr = &r->geometry[g];
        int rc = run_biceps(scenes_dir, g, gr, err);
        if (!rc) rc = run_pronation(scenes_dir, g, gr, err);
        if (!rc) rc = run_combined(scenes_dir, g, gr, err);
        if (rc) return rc;
        for (int c = 0; c < PAPER_NCRITERIA; c++)
            gr->agrees[c] = gr->value[c] >= paper_criteria[c].lo && gr->value[c] <= paper_criteria[c].hi;
    }
    return 0;
}

static void print_value(FILE *f, double v) {
    if (isinf(v)) fprintf(f, "not within the run");
    else if (fabs(v) >= 100) fprintf(f, "%.0f", v);
    else fprintf(f, "%.2f", v);
}

static void print_range(FILE *f, const PaperCriterion *c) {
    if (c->lo <= -1e9) fprintf(f, "below %g", c->hi);
    else if (c->hi >= 1e9) fprintf(f, "above %g", c->lo);
    else fprintf(f, "%g to %g", c->lo, c->hi);
}

void paper_report_print(FILE *f, const PaperReport *r, int markdown) {
    if (markdown) {
        fprintf(f, "| criterion | the paper | agrees when | anatomical geometry (`scenes/`) | paper geometry "
                   "(`scenes/paper_geometry/`) |\n|---|---|---|---|---|\n");
        for (int c = 0; c < PAPER_NCRITERIA; c++) {
            const PaperCriterion *pc = &paper_criteria[c];
            fprintf(f, "| %s | %s (%s) | ", pc->what, pc->paper, pc->source);
            print_range(f, pc);
            for (int g = 0; g < PAPER_GEOMETRY_COUNT; g++) {
                fprintf(f, " | ");
                print_value(f, r->geometry[g].value[c]);
                fprintf(f, ": %s", r->geometry[g].agrees[c] ? "agrees" : "**deviates**");
            }
            fprintf(f, " |\n");
        }
        fprintf(f, "\nNot criteria (the paper gives no numbers):\n\n| | anatomical | paper geometry |\n|---|---|---|\n");
    } else {
        fprintf(f, "paper-report: section VI of the paper, per criterion: the paper, the range taken as agreement, "
                   "then each geometry's value\n");
        for (int c = 0; c < PAPER_NCRITERIA; c++) {
            const PaperCriterion *pc = &paper_criteria[c];
            fprintf(f, "\n%s\n  paper (%s): %s; agrees when ", pc->what, pc->source, pc->paper);
            print_range(f, pc);
            fprintf(f, "\n");
            for (int g = 0; g < PAPER_GEOMETRY_COUNT; g++) {
                fprintf(f, "  %-10s ", paper_geometry_names[g]);
                print_value(f, r->geometry[g].value[c]);
                fprintf(f, "  %s\n", r->geometry[g].agrees[c] ? "agrees" : "deviates");
            }
        }
        fprintf(f, "\nnot criteria (anatomical | paper geometry):\n");
    }
    const PaperGeometryResult *a = &r->geometry[0], *p = &r->geometry[1];
    const char *row = markdown ? "| %s | %s | %s |\n" : "  %-62s %-12s %s\n";
    char va[64], vp[64];
    /* a stop-contact time of -1 is no contact: printed as "none" (stop = 1) */
#define INFO_(label, fmt, x, stop)                                            \
    do {                                                                      \
        if ((stop) && a->x < 0) snprintf(va, sizeof va, "none");              \
        else snprintf(va, sizeof va, fmt, a->x);                              \
        if ((stop) && p->x < 0) snprintf(vp, sizeof vp, "none");              \
        else snprintf(vp, sizeof vp, fmt, p->x);                              \
        fprintf(f, row, label, va, vp);                                       \
    } while (0)
#define INFO(label, fmt, x) INFO_(label, fmt, x, 0)
    INFO("pronation experiment: largest pronation [deg]", "%.1f", pronation_peak_deg);
    INFO("pronation return: time constant (50 % to 10 %, over ln 5) [s]", "%.2f", pronation_decay_s);
    INFO("pronation return: every muscle within 1 mm of its start length and at most 0.25 N, from the impulse's end [s]",
         "%.2f", pronation_muscles_back_s);
    INFO_("combined (VII): first flexion-stop contact [s]", "%.2f", combined_flexion_stop_s, 1);
    INFO_("combined (VII): first pronation-stop contact [s]", "%.2f", combined_pronation_stop_s, 1);
    INFO("combined (VII): peak flexion [deg]", "%.1f", combined_peak_flexion_deg);
    INFO("combined (VII): when [s]", "%.2f", combined_peak_flexion_s);
    INFO("combined (VII): peak pronation [deg]", "%.1f", combined_peak_pronation_deg);
    INFO("combined (VII): when [s]", "%.2f", combined_peak_pronation_s);
    INFO("combined (VII): flexion at 10 s [deg]", "%.1f", combined_end_flexion_deg);
    INFO("combined (VII): pronation at 10 s [deg]", "%.1f", combined_end_pronation_deg);
#undef INFO
#undef INFO_
}
