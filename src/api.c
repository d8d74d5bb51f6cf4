/* The public C API (include/elbowsim/elbowsim.h) over run.c, model.h and sim.h: handles,
 * argument checks and copies. No physics here: inputs go into SimState's input fields,
 * which the stages of sim_step read. */
#include "elbowsim/elbowsim.h"

#include <ctype.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "errors.h"
#include "model.h"
#include "render.h"
#include "output.h"
#include "run.h"
#include "sim.h"
#include "vec3.h"

_Static_assert((int)ELBOWSIM_ERR_INTERNAL == (int)ELBOW_EXIT_INTERNAL &&
                   (int)ELBOWSIM_ERR_ARGUMENT == (int)ELBOW_EXIT_USAGE &&
                   (int)ELBOWSIM_ERR_SCENE == (int)ELBOW_EXIT_SCENE &&
                   (int)ELBOWSIM_ERR_MESH == (int)ELBOW_EXIT_MESH &&
                   (int)ELBOWSIM_ERR_GEOMETRY == (int)ELBOW_EXIT_GEOMETRY &&
                   (int)ELBOWSIM_ERR_SIM_FAULT == (int)ELBOW_EXIT_SIM_FAULT &&
                   (int)ELBOWSIM_ERR_OUTPUT == (int)ELBOW_EXIT_OUTPUT &&
                   (int)ELBOWSIM_ERR_RENDER == (int)ELBOW_EXIT_RENDER,
               "elbowsim.h codes must equal errors.h's exit codes");
/* ELBOWSIM_NO_OVERRIDE (elbowsim.h) and SIM_NO_OVERRIDE (sim.h) are both -1.0 */
_Static_assert(sizeof(((ElbowErrorInfo *)0)->message) >= sizeof(((ElbowError *)0)->msg),
               "ElbowErrorInfo.message holds a whole ElbowError message");

/* the scene's ranges for inputs (scene.c: amplitude_nA, loads' force) */
#define API_MAX_CURRENT_NA 1e4
#define API_MAX_FORCE_N 1e5

/* a CSV column name: "<muscle>_moment_arm_pronation_m" with a 63-character name */
#define API_COLUMN_NAME_MAX OUTPUT_COLUMN_NAME_MAX

struct elbowsim_model {
    ElbowModel m;
    int ncolumns;
    char (*columns)[API_COLUMN_NAME_MAX]; /* the CSV's column names (output.c's csv_header) */
};

/* the views (elbowsim_sim_view): one buffer, refreshed by view_refresh */
enum { VIEW_OFF_TIME = 0, VIEW_OFF_Q = 1, VIEW_OFF_QDOT = 3, VIEW_OFF_MUSCLES = 5 };
#define API_MUSCLE_QUANTITIES 8 /* ELBOWSIM_TENSION .. ELBOWSIM_VOLTAGE */

struct elbowsim_sim {
    const elbowsim_model *model;
    SimState *s;
    dThreadingImplementationID threading; /* this simulation's own (ODE's default is shared) */
    double *view;                         /* VIEW_OFF_MUSCLES + 8 x nmuscles values */
    Renderer *renderer;                   /* kept for the next elbowsim_sim_render */
    int render_width, render_height, render_view; /* what renderer was made for (-1: scene) */
    char last_error[512];
};

const char *elbowsim_version(void) { return ELBOW_VERSION; }

/* ------------------------------------------------------------------ errors --- */

/* n digits at p followed by ':' or the end of the prefix (p < end); returns the value or -1 */
static int parse_uint(const char *p, const char *end) {
    if (p >= end) return -1;
    long v = 0;
    for (const char *q = p; q < end; q++) {
        if (!isdigit((unsigned char)*q)) return -1;
        v = v * 10 + (*q - '0');
        if (v > 100000000) return -1;
    }
    return (int)v;
}

/* a dotted scene key: letters, digits, '_', '-', '.', '[', ']' and nothing else */
static int looks_like_key(const char *p, size_t n) {
    if (n == 0 || n >= sizeof(((ElbowErrorInfo *)0)->key)) return 0;
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)p[i];
        if (!(isalnum(c) || c == '_' || c == '-' || c == '.' || c == '[' || c == ']')) return 0;
    }
    return 1;
}

/* splits "file:line:col: key: what" (any part may be missing) into the struct */
static void error_info(int code, const char *msg, ElbowErrorInfo *out) {
    if (!out) return;
    memset(out, 0, sizeof *out);
    out->code = code;
    snprintf(out->message, sizeof out->message, "%s", msg);
    const char *sep = strstr(msg, ": ");
    if (!sep) return;
    const char *prefix_end = sep;
    /* ":line:col" at the end of the prefix */
    const char *c2 = NULL, *c1 = NULL;
    for (const char *q = msg; q < prefix_end; q++)
        if (*q == ':') {
            c1 = c2;
            c2 = q;
        }
    int line = -1, col = -1;
    if (c1 && c2) {
        line = parse_uint(c1 + 1, c2);
        col = parse_uint(c2 + 1, prefix_end);
    }
    if (line > 0 && col > 0) {
        out->line = line;
        out->column = col;
        prefix_end = c1;
    } else if (memchr(msg, ' ', (size_t)(prefix_end - msg))) {
        return; /* "simulation failed: ..." and the like: no file */
    }
    size_t flen = (size_t)(prefix_end - msg);
    if (flen >= sizeof out->file) flen = sizeof out->file - 1;
    memcpy(out->file, msg, flen);
    out->file[flen] = '\0';
    const char *k = sep + 2, *kend = strstr(k, ": ");
    if (kend && looks_like_key(k, (size_t)(kend - k))) {
        memcpy(out->key, k, (size_t)(kend - k));
        out->key[kend - k] = '\0';
    }
}

static int sim_fail(elbowsim_sim *sim, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
static int sim_fail(elbowsim_sim *sim, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(sim->last_error, sizeof sim->last_error, fmt, ap);
    va_end(ap);
    return ELBOWSIM_ERR_ARGUMENT;
}

/* ------------------------------------------------------------------- model --- */

/* the CSV's columns: output.c's list (output_columns), the one the CLI's timeseries.csv uses */
static int model_columns(elbowsim_model *h) {
    int n = output_columns(&h->m, NULL, 0);
    OutputColumn *cols = calloc((size_t)n, sizeof *cols);
    h->columns = calloc((size_t)n, sizeof *h->columns);
    if (!cols || !h->columns) {
        free(cols);
        return -1;
    }
    output_columns(&h->m, cols, n);
    for (int k = 0; k < n; k++) snprintf(h->columns[k], API_COLUMN_NAME_MAX, "%s", cols[k].name);
    free(cols);
    h->ncolumns = n;
    return 0;
}

int elbowsim_model_load(const char *scene_path, const char *const *overrides, int noverrides,
                        elbowsim_model **out, ElbowErrorInfo *err) {
    if (out) *out = NULL;
    if (!scene_path || !out || noverrides < 0 || (noverrides > 0 && !overrides)) {
        error_info(ELBOWSIM_ERR_ARGUMENT,
                   "elbowsim_model_load: scene_path and out are required, and overrides "
                   "when noverrides > 0",
                   err);
        return ELBOWSIM_ERR_ARGUMENT;
    }
    for (int i = 0; i < noverrides; i++)
        if (!overrides[i]) {
            error_info(ELBOWSIM_ERR_ARGUMENT, "elbowsim_model_load: an override is NULL", err);
            return ELBOWSIM_ERR_ARGUMENT;
        }
    elbowsim_model *h = calloc(1, sizeof *h);
    if (!h) {
        error_info(ELBOWSIM_ERR_INTERNAL, "out of memory", err);
        return ELBOWSIM_ERR_INTERNAL;
    }
    ElbowError e = {0, ""};
    int rc = run_load_model(scene_path, overrides, noverrides, &h->m, &e);
    if (rc) {
        error_info(rc, e.msg, err);
        model_free(&h->m);
        free(h);
        return rc;
    }
    if (model_columns(h)) {
        error_info(ELBOWSIM_ERR_INTERNAL, "out of memory", err);
        elbowsim_model_free(h);
        return ELBOWSIM_ERR_INTERNAL;
    }
    error_info(0, "", err);
    *out = h;
    return 0;
}

void elbowsim_model_free(elbowsim_model *model) {
    if (!model) return;
    model_free(&model->m);
    free(model->columns);
    free(model);
}

int elbowsim_model_count(const elbowsim_model *model, ElbowKind kind) {
    if (!model) return -1;
    switch (kind) {
    case ELBOWSIM_BODY: return model->m.nbodies;
    case ELBOWSIM_MUSCLE: return model->m.nmuscles;
    case ELBOWSIM_NEURON: return model->m.nneurons;
    case ELBOWSIM_LOAD: return model->m.nloads;
    }
    return -1;
}

const char *elbowsim_model_name(const elbowsim_model *model, ElbowKind kind, int index) {
    int n = elbowsim_model_count(model, kind);
    if (n < 0 || index < 0 || index >= n) return NULL;
    switch (kind) {
    case ELBOWSIM_BODY: return model->m.bodies[index].name;
    case ELBOWSIM_MUSCLE: return model->m.muscles[index].name;
    case ELBOWSIM_NEURON: return model->m.neurons[index].name;
    case ELBOWSIM_LOAD: return model->m.loads[index].name;
    }
    return NULL;
}

int elbowsim_model_index(const elbowsim_model *model, ElbowKind kind, const char *name) {
    int n = elbowsim_model_count(model, kind);
    if (!name) return -1;
    for (int i = 0; i < n; i++)
        if (strcmp(elbowsim_model_name(model, kind, i), name) == 0) return i;
    return -1;
}

int elbowsim_model_muscle_neuron(const elbowsim_model *model, int muscle) {
    if (!model || muscle < 0 || muscle >= model->m.nmuscles) return -1;
    return model->m.muscles[muscle].neuron;
}

double elbowsim_model_timestep(const elbowsim_model *model) {
    return model ? model->m.experiment.timestep : NAN;
}

double elbowsim_model_duration(const elbowsim_model *model) {
    return model ? model->m.experiment.duration : NAN;
}

long elbowsim_model_steps(const elbowsim_model *model) {
    if (!model) return -1;
    return (long)llround(model->m.experiment.duration / model->m.experiment.timestep);
}

int elbowsim_model_warning_count(const elbowsim_model *model) { return model ? model->m.nwarnings : -1; }

const char *elbowsim_model_warning(const elbowsim_model *model, int index) {
    if (!model || index < 0 || index >= model->m.nwarnings) return NULL;
    return model->m.warnings[index];
}

/* -------------------------------------------------------------- simulation --- */

/* ODE's worlds share one default (self-threaded) threading implementation whose job lists
 * are not locked; each simulation gets its own, so simulations can step in parallel */
static void use_own_threading(elbowsim_sim *h) {
    dWorldSetStepThreadingImplementation(h->s->world, dThreadingImplementationGetFunctions(h->threading),
                                         h->threading);
    /* energies, elevation and reactions when read (view_refresh, row_values), not every step */
    h->s->lazy_readout = 1;
}

/* the views from the state (elbowsim_sim_view) */
static void view_refresh(elbowsim_sim *h) {
    sim_measure_derived(h->s); /* every reader of the state comes after a view_refresh */
    const SimState *s = h->s;
    double *v = h->view;
    v[VIEW_OFF_TIME] = s->time;
    v[VIEW_OFF_Q] = RAD2DEG(s->flexion);
    v[VIEW_OFF_Q + 1] = RAD2DEG(s->pronation);
    v[VIEW_OFF_QDOT] = RAD2DEG(s->flexion_rate);
    v[VIEW_OFF_QDOT + 1] = RAD2DEG(s->pronation_rate);
    int n = h->model->m.nmuscles;
    for (int q = 0; q < API_MUSCLE_QUANTITIES; q++)
        for (int i = 0; i < n; i++)
            v[VIEW_OFF_MUSCLES + q * n + i] = elbowsim_sim_muscle(h, (ElbowMuscleQuantity)q, i);
}

static pthread_once_t ode_reference_once = PTHREAD_ONCE_INIT;
static void ode_reference(void) { dInitODE2(0); /* never closed: see elbowsim_thread_init */ }

int elbowsim_thread_init(void) {
    if (pthread_once(&ode_reference_once, ode_reference)) return ELBOWSIM_ERR_INTERNAL;
    return dAllocateODEDataForThread(dAllocateMaskAll) ? 0 : ELBOWSIM_ERR_INTERNAL;
}

int elbowsim_sim_create(const elbowsim_model *model, elbowsim_sim **out, ElbowErrorInfo *err) {
    if (out) *out = NULL;
    if (!model || !out) {
        error_info(ELBOWSIM_ERR_ARGUMENT, "elbowsim_sim_create: model and out are required", err);
        return ELBOWSIM_ERR_ARGUMENT;
    }
    elbowsim_sim *h = calloc(1, sizeof *h);
    if (!h) {
        error_info(ELBOWSIM_ERR_INTERNAL, "out of memory", err);
        return ELBOWSIM_ERR_INTERNAL;
    }
    ElbowError e = {0, ""};
    h->model = model;
    h->render_view = -2; /* no renderer yet */
    h->view = calloc(VIEW_OFF_MUSCLES + (size_t)API_MUSCLE_QUANTITIES * (size_t)model->m.nmuscles, sizeof *h->view);
    h->threading = dThreadingAllocateSelfThreadedImplementation();
    h->s = h->view && h->threading ? sim_create(&model->m, &e) : NULL;
    if (!h->s) {
        int rc = h->view && h->threading ? (e.code ? e.code : ELBOWSIM_ERR_INTERNAL) : ELBOWSIM_ERR_INTERNAL;
        error_info(rc, h->view && h->threading ? e.msg : "out of memory", err);
        if (h->threading) dThreadingFreeImplementation(h->threading);
        free(h->view);
        free(h);
        return rc;
    }
    use_own_threading(h);
    view_refresh(h);
    error_info(0, "", err);
    *out = h;
    return 0;
}

void elbowsim_sim_destroy(elbowsim_sim *sim) {
    if (!sim) return;
    render_destroy(sim->renderer);
    dWorldSetStepThreadingImplementation(sim->s->world, NULL, NULL);
    sim_destroy(sim->s);
    dThreadingFreeImplementation(sim->threading);
    free(sim->view);
    free(sim);
}

int elbowsim_sim_step(elbowsim_sim *sim, long nsteps) {
    if (!sim) return ELBOWSIM_ERR_ARGUMENT;
    sim->last_error[0] = '\0';
    if (nsteps < 0) return sim_fail(sim, "elbowsim_sim_step: nsteps %ld is negative", nsteps);
    int rc = 0;
    if (sim->s->fault) rc = ELBOWSIM_ERR_SIM_FAULT;
    for (long k = 0; k < nsteps && !rc; k++)
        if (sim_step(sim->s)) rc = ELBOWSIM_ERR_SIM_FAULT;
    view_refresh(sim);
    return rc;
}

int elbowsim_sim_reset(elbowsim_sim *sim) {
    if (!sim) return ELBOWSIM_ERR_ARGUMENT;
    sim->last_error[0] = '\0';
    /* a fresh state from the same model: the same ODE calls in the same order as the first
     * sim_create, hence bit-identical stepping */
    ElbowError e = {0, ""};
    SimState *fresh = sim_create(&sim->model->m, &e);
    if (!fresh) {
        snprintf(sim->last_error, sizeof sim->last_error, "%s", e.msg);
        return e.code ? e.code : ELBOWSIM_ERR_INTERNAL;
    }
    dWorldSetStepThreadingImplementation(sim->s->world, NULL, NULL);
    sim_destroy(sim->s);
    sim->s = fresh;
    use_own_threading(sim);
    view_refresh(sim);
    return 0;
}

double elbowsim_sim_time(const elbowsim_sim *sim) { return sim ? sim->s->time : NAN; }

long elbowsim_sim_step_count(const elbowsim_sim *sim) { return sim ? sim->s->step : -1; }

const char *elbowsim_sim_fault(const elbowsim_sim *sim) {
    if (!sim) return "";
    return sim->s->fault ? sim->s->fault_msg : "";
}

const char *elbowsim_sim_last_error(const elbowsim_sim *sim) { return sim ? sim->last_error : ""; }

/* ------------------------------------------------------------------ inputs --- */

/* index i of a kind with n things; sets the error and returns nonzero when out of range */
static int bad_index(elbowsim_sim *sim, const char *what, int i, int n) {
    if (i >= 0 && i < n) return 0;
    return sim_fail(sim, "%s index %d is out of range (the model has %d)", what, i, n);
}

static int bad_vector(elbowsim_sim *sim, const char *what, const double v[3], double bound,
                      const char *unit) {
    for (int k = 0; k < 3; k++)
        if (!(isfinite(v[k]) && fabs(v[k]) <= bound))
            return sim_fail(sim, "%s[%d] = %g must be finite and within +-%g %s", what, k, v[k], bound, unit);
    return 0;
}

int elbowsim_sim_set_neuron_current(elbowsim_sim *sim, int neuron, double current_nA) {
    if (!sim) return ELBOWSIM_ERR_ARGUMENT;
    sim->last_error[0] = '\0';
    if (bad_index(sim, "neuron", neuron, sim->model->m.nneurons)) return ELBOWSIM_ERR_ARGUMENT;
    if (!(isfinite(current_nA) && fabs(current_nA) <= API_MAX_CURRENT_NA))
        return sim_fail(sim, "neuron current %g nA must be finite and within +-%g nA", current_nA,
                        API_MAX_CURRENT_NA);
    sim->s->input_current[neuron] = current_nA;
    return 0;
}

/* the muscle's input as the scene gives it (its neuron, or its constant excitation) */
static void restore_muscle_input(SimState *s, int i) {
    const ElbowModel *m = s->model;
    const MuscleDef *md = &m->muscles[i];
    MuscleState *ms = &s->muscle[i];
    ms->voltage = md->neuron >= 0
                      ? neuron_membrane_voltage(&m->neurons[md->neuron].params, &s->neuron[md->neuron])
                      : SIM_PASSIVE_VOLTAGE;
    ms->excitation = muscle_excitation(md, ms->voltage);
}

int elbowsim_sim_set_excitation(elbowsim_sim *sim, int muscle, double excitation) {
    if (!sim) return ELBOWSIM_ERR_ARGUMENT;
    sim->last_error[0] = '\0';
    if (bad_index(sim, "muscle", muscle, sim->model->m.nmuscles)) return ELBOWSIM_ERR_ARGUMENT;
    if (excitation == ELBOWSIM_NO_OVERRIDE) {
        sim->s->input_excitation[muscle] = SIM_NO_OVERRIDE;
        restore_muscle_input(sim->s, muscle);
        view_refresh(sim);
        return 0;
    }
    if (!(excitation >= 0.0 && excitation <= 1.0))
        return sim_fail(sim, "excitation %g must be in [0, 1] (or ELBOWSIM_NO_OVERRIDE)", excitation);
    sim->s->input_excitation[muscle] = excitation;
    sim_apply_excitation_overrides(sim->s);
    view_refresh(sim);
    return 0;
}

int elbowsim_sim_set_load(elbowsim_sim *sim, int load, const double force_world[3]) {
    if (!sim) return ELBOWSIM_ERR_ARGUMENT;
    sim->last_error[0] = '\0';
    if (bad_index(sim, "load", load, sim->model->m.nloads)) return ELBOWSIM_ERR_ARGUMENT;
    if (!force_world) {
        sim->s->load_override[load] = 0;
        return 0;
    }
    if (bad_vector(sim, "load force", force_world, API_MAX_FORCE_N, "N")) return ELBOWSIM_ERR_ARGUMENT;
    const ElbowModel *m = &sim->model->m;
    if (model_body_root(m, m->loads[load].body) == m->elbow.humerus)
        return sim_fail(sim, "load '%s' acts on the fixed humerus: a force there has no effect",
                        m->loads[load].name);
    memcpy(sim->s->load_override_force[load], force_world, 3 * sizeof(double));
    sim->s->load_override[load] = 1;
    return 0;
}

int elbowsim_sim_set_load_named(elbowsim_sim *sim, const char *name, const double force_world[3]) {
    if (!sim) return ELBOWSIM_ERR_ARGUMENT;
    sim->last_error[0] = '\0';
    if (!name) return sim_fail(sim, "elbowsim_sim_set_load_named: no name given");
    int i = elbowsim_model_index(sim->model, ELBOWSIM_LOAD, name);
    if (i < 0) {
        const ElbowModel *m = &sim->model->m;
        char names[256] = "";
        for (int k = 0; k < m->nloads; k++) {
            size_t len = strlen(names);
            snprintf(names + len, sizeof names - len, "%s%s", k ? ", " : "", m->loads[k].name);
        }
        return sim_fail(sim, "no load named '%s' in the scene (loads: %s)", name, m->nloads ? names : "none");
    }
    return elbowsim_sim_set_load(sim, i, force_world);
}

int elbowsim_sim_set_body_force(elbowsim_sim *sim, int body, const double point_ref[3],
                                const double force_world[3]) {
    if (!sim) return ELBOWSIM_ERR_ARGUMENT;
    sim->last_error[0] = '\0';
    const ElbowModel *m = &sim->model->m;
    if (bad_index(sim, "body", body, m->nbodies)) return ELBOWSIM_ERR_ARGUMENT;
    if (!force_world) {
        sim->s->body_force_on[body] = 0;
        return 0;
    }
    if (model_body_root(m, body) == m->elbow.humerus)
        return sim_fail(sim, "body '%s' is the fixed humerus (or welded to it): a force on it has no effect",
                        m->bodies[body].name);
    if (!point_ref) return sim_fail(sim, "elbowsim_sim_set_body_force: no point given");
    if (bad_vector(sim, "point", point_ref, 10.0, "m") ||
        bad_vector(sim, "force", force_world, API_MAX_FORCE_N, "N"))
        return ELBOWSIM_ERR_ARGUMENT;
    memcpy(sim->s->body_force_point[body], point_ref, 3 * sizeof(double));
    memcpy(sim->s->body_force[body], force_world, 3 * sizeof(double));
    sim->s->body_force_on[body] = 1;
    return 0;
}

int elbowsim_sim_clear_inputs(elbowsim_sim *sim) {
    if (!sim) return ELBOWSIM_ERR_ARGUMENT;
    sim->last_error[0] = '\0';
    const ElbowModel *m = &sim->model->m;
    SimState *s = sim->s;
    for (int k = 0; k < m->nneurons; k++) s->input_current[k] = 0.0;
    for (int i = 0; i < m->nmuscles; i++)
        if (s->input_excitation[i] != SIM_NO_OVERRIDE) {
            s->input_excitation[i] = SIM_NO_OVERRIDE;
            restore_muscle_input(s, i);
        }
    memset(s->load_override, 0, sizeof s->load_override);
    memset(s->body_force_on, 0, sizeof s->body_force_on);
    view_refresh(sim);
    return 0;
}

/* ------------------------------------------------------------------- state --- */

int elbowsim_sim_state(const elbowsim_sim *sim, ElbowState *out) {
    if (!sim || !out) return ELBOWSIM_ERR_ARGUMENT;
    const SimState *s = sim->s;
    memset(out, 0, sizeof *out);
    out->time = s->time;
    out->step = s->step;
    out->flexion = s->flexion;
    out->pronation = s->pronation;
    out->flexion_rate = s->flexion_rate;
    out->pronation_rate = s->pronation_rate;
    out->forearm_elevation = s->forearm_elevation;
    out->residual_eq3 = s->residual_eq3;
    out->residual_eq4 = s->residual_eq4;
    out->residual_eq5 = s->residual_eq5;
    out->residual_eq6 = s->residual_eq6;
    out->kinetic_energy = s->kinetic_energy;
    out->potential_energy = s->potential_energy;
    out->work = s->work_in;
    out->energy_balance = s->kinetic_energy + s->potential_energy - s->work_in; /* as output.c's CSV */
    out->faulted = s->fault != 0;
    return 0;
}

/* the public kinds are the core's (sim.h SimWarningKind), value for value */
_Static_assert((int)ELBOWSIM_WARN_COUNT == (int)SIM_WARN_COUNT, "warning kinds");
_Static_assert((int)ELBOWSIM_WARN_NEURON_ABOVE_THRESHOLD == (int)SIM_WARN_NEURON_ABOVE_THRESHOLD &&
                   (int)ELBOWSIM_WARN_FIBER_AT_MIN == (int)SIM_WARN_FIBER_AT_MIN &&
                   (int)ELBOWSIM_WARN_STOP_IMPACT == (int)SIM_WARN_STOP_IMPACT &&
                   (int)ELBOWSIM_WARN_TENSION_CLAMPED == (int)SIM_WARN_TENSION_CLAMPED &&
                   (int)ELBOWSIM_WARN_TENDON_SLACK == (int)SIM_WARN_TENDON_SLACK,
               "warning kinds");

long elbowsim_sim_warning_count(const elbowsim_sim *sim, ElbowWarningKind kind) {
    if (!sim || (int)kind < 0 || (int)kind >= SIM_WARN_COUNT) return -1;
    return sim->s->warning[kind].count;
}

double elbowsim_sim_warning_first_time(const elbowsim_sim *sim, ElbowWarningKind kind) {
    if (!sim || (int)kind < 0 || (int)kind >= SIM_WARN_COUNT) return NAN;
    return sim->s->warning[kind].first_time;
}

const char *elbowsim_warning_name(ElbowWarningKind kind) {
    return (int)kind >= 0 && (int)kind < SIM_WARN_COUNT ? sim_warning_names[kind] : NULL;
}

double elbowsim_sim_muscle(const elbowsim_sim *sim, ElbowMuscleQuantity quantity, int muscle) {
    if (!sim || muscle < 0 || muscle >= sim->model->m.nmuscles) return NAN;
    const MuscleState *ms = &sim->s->muscle[muscle];
    switch (quantity) {
    case ELBOWSIM_TENSION: return ms->tension;
    case ELBOWSIM_LENGTH: return ms->length;
    case ELBOWSIM_SPEED: return ms->speed;
    case ELBOWSIM_ACTIVATION: return ms->activation;
    case ELBOWSIM_MOMENT_ARM_FLEXION: return ms->moment_arm[COORD_FLEXION];
    case ELBOWSIM_MOMENT_ARM_PRONATION: return ms->moment_arm[COORD_PRONATION];
    case ELBOWSIM_EXCITATION: return ms->excitation;
    case ELBOWSIM_VOLTAGE: return 1000.0 * ms->voltage; /* as output.c's CSV */
    }
    return NAN;
}

int elbowsim_sim_muscles(const elbowsim_sim *sim, ElbowMuscleQuantity quantity, double *out, int capacity) {
    if (!sim || !out) return ELBOWSIM_ERR_ARGUMENT;
    int n = sim->model->m.nmuscles;
    if (capacity < n || quantity < ELBOWSIM_TENSION || quantity > ELBOWSIM_VOLTAGE)
        return ELBOWSIM_ERR_ARGUMENT;
    for (int i = 0; i < n; i++) out[i] = elbowsim_sim_muscle(sim, quantity, i);
    return 0;
}

int elbowsim_sim_neuron_voltages(const elbowsim_sim *sim, double *out, int capacity) {
    if (!sim || !out) return ELBOWSIM_ERR_ARGUMENT;
    const ElbowModel *m = &sim->model->m;
    if (capacity < m->nneurons) return ELBOWSIM_ERR_ARGUMENT;
    for (int k = 0; k < m->nneurons; k++)
        out[k] = 1000.0 * neuron_membrane_voltage(&m->neurons[k].params, &sim->s->neuron[k]);
    return 0;
}

int elbowsim_sim_load_force(const elbowsim_sim *sim, int load, double force_world[3]) {
    if (!sim || !force_world || load < 0 || load >= sim->model->m.nloads) return ELBOWSIM_ERR_ARGUMENT;
    memcpy(force_world, sim->s->load_force[load], 3 * sizeof(double));
    return 0;
}

/* --------------------------------------------- added in API version 2 --- */

const double *elbowsim_sim_view(const elbowsim_sim *sim, int view, int *length) {
    int n = sim ? sim->model->m.nmuscles : 0, len = 0;
    const double *p = NULL;
    if (sim) {
        if (view == ELBOWSIM_VIEW_TIME) p = sim->view + VIEW_OFF_TIME, len = 1;
        else if (view == ELBOWSIM_VIEW_Q_DEG) p = sim->view + VIEW_OFF_Q, len = 2;
        else if (view == ELBOWSIM_VIEW_QDOT_DEG_S) p = sim->view + VIEW_OFF_QDOT, len = 2;
        else if (view >= ELBOWSIM_VIEW_MUSCLE && view < ELBOWSIM_VIEW_MUSCLE + API_MUSCLE_QUANTITIES)
            p = sim->view + VIEW_OFF_MUSCLES + (size_t)(view - ELBOWSIM_VIEW_MUSCLE) * (size_t)n, len = n;
    }
    if (length) *length = len;
    return p;
}

int elbowsim_model_column_count(const elbowsim_model *model) { return model ? model->ncolumns : -1; }

const char *elbowsim_model_column_name(const elbowsim_model *model, int column) {
    if (!model || column < 0 || column >= model->ncolumns) return NULL;
    return model->columns[column];
}

int elbowsim_model_record_every(const elbowsim_model *model) { return model ? model->m.output.record_every : -1; }

/* output.c's row, unformatted */
static void row_values(SimState *s, double *out) {
    sim_measure_derived(s);
    output_row_values(s, out);
}

int elbowsim_sim_row(const elbowsim_sim *sim, double *out, int capacity) {
    if (!sim || !out || capacity < sim->model->ncolumns) return ELBOWSIM_ERR_ARGUMENT;
    row_values(sim->s, out);
    return 0;
}

long elbowsim_record_row_count(long nsteps, int every) {
    if (nsteps < 0 || every < 1) return -1;
    return 1 + nsteps / every + (nsteps % every != 0);
}

int elbowsim_sim_record(elbowsim_sim *sim, long nsteps, int every, double *rows, long capacity_rows, long *nrows) {
    if (nrows) *nrows = 0;
    if (!sim) return ELBOWSIM_ERR_ARGUMENT;
    sim->last_error[0] = '\0';
    long need = elbowsim_record_row_count(nsteps, every);
    if (need < 0) return sim_fail(sim, "elbowsim_sim_record: nsteps %ld must be >= 0 and every %d >= 1", nsteps, every);
    if (!rows || capacity_rows < need)
        return sim_fail(sim, "elbowsim_sim_record: room for %ld rows needed, %ld given", need, rows ? capacity_rows : 0);
    const int nc = sim->model->ncolumns;
    SimState *s = sim->s;
    long r = 0;
    row_values(s, rows + (size_t)r++ * (size_t)nc);
    int rc = s->fault ? ELBOWSIM_ERR_SIM_FAULT : 0;
    /* run.c's run_model loop: a row when the step count is a multiple of every, or at the end */
    for (long k = 0; k < nsteps && !rc; k++) {
        if (sim_step(s)) {
            rc = ELBOWSIM_ERR_SIM_FAULT;
            row_values(s, rows + (size_t)r++ * (size_t)nc); /* the faulty state, for diagnosis */
            break;
        }
        if (s->step % every == 0 || k + 1 == nsteps) row_values(s, rows + (size_t)r++ * (size_t)nc);
    }
    if (nrows) *nrows = r;
    view_refresh(sim);
    return rc;
}

int elbowsim_model_moment_arms(const elbowsim_model *model, ElbowCoordinate coordinate, double step_deg,
                               double *angles_deg, double *arms, long capacity_rows, long *nrows,
                               ElbowErrorInfo *err) {
    if (nrows) *nrows = 0;
    if (!model || !nrows) {
        error_info(ELBOWSIM_ERR_ARGUMENT, "elbowsim_model_moment_arms: model and nrows are required", err);
        return ELBOWSIM_ERR_ARGUMENT;
    }
    if (coordinate != ELBOWSIM_COORD_FLEXION && coordinate != ELBOWSIM_COORD_PRONATION) {
        error_info(ELBOWSIM_ERR_ARGUMENT, "moment arms: the coordinate is flexion or pronation", err);
        return ELBOWSIM_ERR_ARGUMENT;
    }
    /* the CLI's --step range (main.c) */
    if (!(step_deg > 0.01 && step_deg <= 90)) {
        char msg[160];
        snprintf(msg, sizeof msg, "moment arms: step_deg %g must be in (0.01, 90] degrees", step_deg);
        error_info(ELBOWSIM_ERR_ARGUMENT, msg, err);
        return ELBOWSIM_ERR_ARGUMENT;
    }
    ElbowError e = {0, ""};
    int c = coordinate == ELBOWSIM_COORD_FLEXION ? COORD_FLEXION : COORD_PRONATION;
    long rows = run_moment_arms(&model->m, c, step_deg, NULL, NULL, 0, &e);
    *nrows = rows;
    error_info(0, "", err);
    if (!angles_deg || !arms) return 0;
    if (capacity_rows < 0) capacity_rows = 0;
    long got = run_moment_arms(&model->m, c, step_deg, angles_deg, arms, capacity_rows, &e);
    if (got < 0) {
        error_info((int)-got, e.msg, err);
        return (int)-got;
    }
    long filled = got < capacity_rows ? got : capacity_rows;
    for (long r = 0; r < filled; r++) angles_deg[r] = RAD2DEG(angles_deg[r]);
    return 0;
}

int elbowsim_sim_render(elbowsim_sim *sim, int width, int height, const char *view, unsigned char *rgb,
                        long capacity) {
    if (!sim) return ELBOWSIM_ERR_ARGUMENT;
    sim->last_error[0] = '\0';
    if (width < 16 || width > 8192 || height < 16 || height > 8192)
        return sim_fail(sim, "render: width %d and height %d must be within 16..8192 px", width, height);
    int v = -1; /* the scene's view */
    if (view) {
        for (int k = 0; k < CAMERA_VIEW_COUNT; k++)
            if (k != VIEW_CUSTOM && strcmp(view, camera_view_names[k]) == 0) v = k;
        if (v < 0)
            return sim_fail(sim, "render: view '%s' is not one of front, side, top, follow (or None for the "
                                 "scene's camera)", view);
    }
    if (!rgb || capacity < (long)width * height * 3)
        return sim_fail(sim, "render: the buffer needs %ld bytes", (long)width * height * 3);
    const ElbowModel *m = &sim->model->m;
    ElbowError e = {0, ""};
    if (!sim->renderer || sim->render_width != width || sim->render_height != height || sim->render_view != v) {
        render_destroy(sim->renderer);
        sim->renderer = NULL;
        RenderDef r = m->render;
        r.width = width;
        r.height = height;
        if (v >= 0) r.view = (CameraView)v;
        sim->renderer = render_create(m, &r, &e);
        if (!sim->renderer) {
            snprintf(sim->last_error, sizeof sim->last_error, "%s", e.msg);
            return e.code == ELBOW_EXIT_SCENE ? ELBOWSIM_ERR_ARGUMENT : ELBOWSIM_ERR_RENDER;
        }
        sim->render_width = width;
        sim->render_height = height;
        sim->render_view = v;
    }
    if (render_draw(sim->renderer, m, sim->s, &e)) {
        snprintf(sim->last_error, sizeof sim->last_error, "%s", e.msg);
        return ELBOWSIM_ERR_RENDER;
    }
    const unsigned char *px = render_pixels(sim->renderer);
    for (long i = 0, n = (long)width * height; i < n; i++) {
        rgb[3 * i] = px[4 * i];
        rgb[3 * i + 1] = px[4 * i + 1];
        rgb[3 * i + 2] = px[4 * i + 2];
    }
    return 0;
}

/* --------------------------------------------- added in API version 3 --- */

typedef struct {
    elbowsim_sim *const *sims;
    int nsims;
    long nsteps;
    int next;          /* the next simulation to take (under lock) */
    int faults;        /* simulations that stopped at a fault */
    int init_failed;   /* workers whose elbowsim_thread_init failed */
    pthread_mutex_t lock;
} SimsBatch;

static void *sims_worker(void *arg) {
    SimsBatch *b = arg;
    int ok = elbowsim_thread_init() == 0; /* ODE's per-thread data, before any step */
    for (;;) {
        pthread_mutex_lock(&b->lock);
        if (!ok) b->init_failed++;
        int i = ok && b->next < b->nsims ? b->next++ : -1;
        pthread_mutex_unlock(&b->lock);
        if (i < 0) break;
        if (elbowsim_sim_step(b->sims[i], b->nsteps) == ELBOWSIM_ERR_SIM_FAULT) {
            pthread_mutex_lock(&b->lock);
            b->faults++;
            pthread_mutex_unlock(&b->lock);
        }
    }
    if (ok) dCleanupODEAllDataForThread();
    return NULL;
}

int elbowsim_sims_step(elbowsim_sim *const *sims, int nsims, long nsteps, int nthreads) {
    if (!sims || nsims < 0 || nsteps < 0 || nthreads < 1 || nthreads > 256) return ELBOWSIM_ERR_ARGUMENT;
    for (int i = 0; i < nsims; i++) {
        if (!sims[i]) return ELBOWSIM_ERR_ARGUMENT;
        for (int j = 0; j < i; j++)
            if (sims[j] == sims[i]) return ELBOWSIM_ERR_ARGUMENT;
    }
    if (nsims == 0) return 0;
    SimsBatch b = {sims, nsims, nsteps, 0, 0, 0, PTHREAD_MUTEX_INITIALIZER};
    int nt = nthreads < nsims ? nthreads : nsims;
    pthread_t tid[256];
    int started = 0;
    /* the workers wait at the lock until every thread has started, so that a failed start
     * leaves every simulation unstepped */
    pthread_mutex_lock(&b.lock);
    for (; started < nt; started++)
        if (pthread_create(&tid[started], NULL, sims_worker, &b)) break;
    if (started < nt) b.next = nsims; /* nothing left to take: the started workers return */
    pthread_mutex_unlock(&b.lock);
    for (int t = 0; t < started; t++) pthread_join(tid[t], NULL);
    if (started < nt) return ELBOWSIM_ERR_INTERNAL;
    if (b.init_failed && b.next < nsims) return ELBOWSIM_ERR_INTERNAL; /* no worker could step */
    return b.faults ? ELBOWSIM_ERR_SIM_FAULT : 0;
}
