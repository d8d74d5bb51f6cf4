/* test_api: the public C API (include/elbowsim/elbowsim.h, src/api.c), only through the
 * public header plus run_scene (run.h) to make the CLI's CSV to compare with.
 *  - loading: errors split into file, line, column, key; model queries;
 *  - misuse of every function: NULL handles, bad indices, NaN and out-of-range inputs give
 *    error codes, never a crash, and leave the state untouched (bit-identical stepping);
 *  - stepping through the API is bit-identical to `elbowsim run`'s timeseries.csv (every
 *    row, as printed) for shipped scenes; reset reruns bit-identically;
 *  - inputs against physics and against the scene: a neuron current follows the neuron's
 *    closed form; a load set through the API equals the same load in the scene, bit for bit;
 *    a user body force equals the same scene load; excitation overrides read back;
 *  - a fault is reported with its message and sticks until reset. */
#include "elbowsim/elbowsim.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "numfmt.h"
#include "output.h"
#include "run.h"
#include "test.h"

#define RAD2DEG_(x) ((x)*57.295779513082320876798154814105)

static elbowsim_model *load(const char *scene, const char *const *ov, int n) {
    elbowsim_model *m = NULL;
    ElbowErrorInfo e;
    if (elbowsim_model_load(scene, ov, n, &m, &e)) {
        fprintf(stderr, "load %s: %s\n", scene, e.message);
        return NULL;
    }
    return m;
}

/* ---------------------------------------------------------------- loading --- */

static int test_version(void) {
    ENSURE(strcmp(elbowsim_version(), ELBOW_VERSION) == 0);
    ENSURE(ELBOWSIM_API_VERSION >= 1);
    return 0;
}

static int test_load_error_fields(void) {
    elbowsim_model *m = (elbowsim_model *)&m; /* set to NULL on failure */
    ElbowErrorInfo e;
    /* a value error in a file: file, line, column and key split out */
    ENSURE(elbowsim_model_load("tests/bad/enum_typo.yaml", NULL, 0, &m, &e) == ELBOWSIM_ERR_SCENE);
    ENSURE(m == NULL);
    ENSURE(e.code == ELBOWSIM_ERR_SCENE);
    ENSURE(strcmp(e.file, "tests/bad/enum_typo.yaml") == 0);
    ENSURE(e.line == 5 && e.column == 18);
    ENSURE(strcmp(e.key, "model.elbow.humeroulnar") == 0);
    ENSURE(strstr(e.message, "tests/bad/enum_typo.yaml:5:18: model.elbow.humeroulnar: expected one of") ==
           e.message);
    /* an override: the --set text is the "file" */
    const char *ov[] = {"experiment.timestep=-1"};
    ENSURE(elbowsim_model_load("scenes/elbow.yaml", ov, 1, &m, &e) == ELBOWSIM_ERR_SCENE);
    ENSURE(strcmp(e.key, "experiment.timestep") == 0);
    ENSURE(strcmp(e.file, "--set experiment.timestep=-1") == 0);
    ENSURE(e.line == 1 && e.column > 1);
    /* a geometry error names file and key, no position */
    ENSURE(elbowsim_model_load("tests/bad/geometry.yaml", NULL, 0, &m, &e) == ELBOWSIM_ERR_GEOMETRY);
    ENSURE(strcmp(e.file, "tests/bad/geometry.yaml") == 0);
    ENSURE(e.line == 0 && e.column == 0);
    ENSURE(strcmp(e.key, "model.elbow") == 0);
    /* a missing file */
    ENSURE(elbowsim_model_load("tests/no_such_scene.yaml", NULL, 0, &m, &e) == ELBOWSIM_ERR_SCENE);
    ENSURE(strcmp(e.file, "tests/no_such_scene.yaml") == 0 && e.key[0] == '\0');
    /* misuse */
    ENSURE(elbowsim_model_load(NULL, NULL, 0, &m, &e) == ELBOWSIM_ERR_ARGUMENT &&
           e.code == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_model_load("scenes/elbow.yaml", NULL, 0, NULL, &e) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_model_load("scenes/elbow.yaml", NULL, 1, &m, &e) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_model_load("scenes/elbow.yaml", ov, -1, &m, NULL) == ELBOWSIM_ERR_ARGUMENT);
    const char *nullov[] = {NULL};
    ENSURE(elbowsim_model_load("scenes/elbow.yaml", nullov, 1, &m, &e) == ELBOWSIM_ERR_ARGUMENT);
    /* success clears the struct; err may be NULL */
    ENSURE(elbowsim_model_load("scenes/elbow.yaml", NULL, 0, &m, &e) == 0 && e.code == 0 &&
           e.message[0] == '\0');
    elbowsim_model_free(m);
    ENSURE(elbowsim_model_load("scenes/elbow.yaml", NULL, 0, &m, NULL) == 0);
    elbowsim_model_free(m);
    elbowsim_model_free(NULL);
    return 0;
}

static int test_model_queries(void) {
    const char *ov[] = {"experiment.duration=0.25"};
    elbowsim_model *m = load("scenes/loads.yaml", ov, 1);
    ENSURE(m);
    ENSURE(elbowsim_model_count(m, ELBOWSIM_BODY) == 4);
    ENSURE(elbowsim_model_count(m, ELBOWSIM_MUSCLE) == 9);
    ENSURE(elbowsim_model_count(m, ELBOWSIM_NEURON) == 9);
    ENSURE(elbowsim_model_count(m, ELBOWSIM_LOAD) == 1);
    ENSURE(strcmp(elbowsim_model_name(m, ELBOWSIM_BODY, 0), "humerus") == 0);
    ENSURE(strcmp(elbowsim_model_name(m, ELBOWSIM_LOAD, 0), "weight") == 0);
    ENSURE(elbowsim_model_index(m, ELBOWSIM_BODY, "hand") == 3);
    ENSURE(elbowsim_model_index(m, ELBOWSIM_LOAD, "weight") == 0);
    for (int k = ELBOWSIM_BODY; k <= ELBOWSIM_LOAD; k++)
        for (int i = 0; i < elbowsim_model_count(m, (ElbowKind)k); i++)
            ENSURE(elbowsim_model_index(m, (ElbowKind)k, elbowsim_model_name(m, (ElbowKind)k, i)) == i);
    int tri = elbowsim_model_index(m, ELBOWSIM_MUSCLE, "triceps");
    ENSURE(tri >= 0);
    ENSURE(elbowsim_model_muscle_neuron(m, tri) == elbowsim_model_index(m, ELBOWSIM_NEURON, "triceps_mn"));
    ENSURE(elbowsim_model_timestep(m) == 0.001);
    ENSURE(elbowsim_model_duration(m) == 0.25);
    ENSURE(elbowsim_model_steps(m) == 250);
    /* the shipped model draws no warning */
    ENSURE(elbowsim_model_warning_count(m) == 0);
    ENSURE(elbowsim_model_warning(m, elbowsim_model_warning_count(m)) == NULL);
    /* misuse */
    ENSURE(elbowsim_model_count(NULL, ELBOWSIM_BODY) == -1);
    ENSURE(elbowsim_model_count(m, (ElbowKind)7) == -1);
    ENSURE(elbowsim_model_name(m, ELBOWSIM_BODY, 4) == NULL &&
           elbowsim_model_name(m, ELBOWSIM_BODY, -1) == NULL);
    ENSURE(elbowsim_model_name(NULL, ELBOWSIM_BODY, 0) == NULL);
    ENSURE(elbowsim_model_index(m, ELBOWSIM_BODY, "femur") == -1 &&
           elbowsim_model_index(m, ELBOWSIM_BODY, NULL) == -1);
    ENSURE(elbowsim_model_index(NULL, ELBOWSIM_BODY, "hand") == -1);
    ENSURE(elbowsim_model_muscle_neuron(m, 9) == -1 && elbowsim_model_muscle_neuron(NULL, 0) == -1);
    ENSURE(isnan(elbowsim_model_timestep(NULL)) && isnan(elbowsim_model_duration(NULL)));
    ENSURE(elbowsim_model_steps(NULL) == -1 && elbowsim_model_warning_count(NULL) == -1);
    ENSURE(elbowsim_model_warning(NULL, 0) == NULL);
    elbowsim_model_free(m);
    /* a warning: a hand mesh scaled by 10, over 1 m long */
    const char *big[] = {"model.bodies.hand.scale=10"};
    m = load("scenes/elbow.yaml", big, 1);
    ENSURE(m);
    ENSURE(elbowsim_model_warning_count(m) >= 1);
    ENSURE(strstr(elbowsim_model_warning(m, 0), "hand") != NULL);
    elbowsim_model_free(m);
    return 0;
}

/* ------------------------------------------------------------- simulation --- */

/* every double the API reports, after each of n steps, into buf (n+1 rows of width w) */
static int record(elbowsim_sim *s, int n, double *buf, int *width) {
    int w = 0;
    for (int k = 0; k <= n; k++) {
        if (k && elbowsim_sim_step(s, 1)) return 1;
        ElbowState st;
        elbowsim_sim_state(s, &st);
        double *row = buf + (size_t)k * 512;
        int c = 0;
        double head[] = {st.time,           st.flexion,           st.pronation,      st.flexion_rate,
                         st.pronation_rate, st.forearm_elevation, st.residual_eq3,   st.residual_eq4,
                         st.residual_eq5,   st.residual_eq6,      st.kinetic_energy, st.potential_energy,
                         st.work,           st.energy_balance};
        for (size_t i = 0; i < sizeof head / sizeof head[0]; i++) row[c++] = head[i];
        for (int q = ELBOWSIM_TENSION; q <= ELBOWSIM_VOLTAGE; q++) {
            if (elbowsim_sim_muscles(s, (ElbowMuscleQuantity)q, row + c, 512 - c)) return 1;
            c += 9;
        }
        c += 0;
        if (elbowsim_sim_neuron_voltages(s, row + c, 512 - c)) return 1;
        c += 9;
        w = c;
    }
    *width = w;
    return 0;
}

static int test_reset_is_bit_identical(void) {
    const char *ov[] = {"experiment.duration=0.3", "sweep=null"};
    elbowsim_model *m = load("scenes/loads.yaml", ov, 2);
    ENSURE(m);
    elbowsim_sim *s = NULL;
    ENSURE(elbowsim_sim_create(m, &s, NULL) == 0);
    enum { N = 300 };
    double *a = calloc((N + 1) * 512, sizeof *a), *b = calloc((N + 1) * 512, sizeof *b);
    int wa = 0, wb = 0;
    ENSURE(record(s, N, a, &wa) == 0);
    ENSURE(elbowsim_sim_time(s) == 0.3 && elbowsim_sim_step_count(s) == N);
    ENSURE(elbowsim_sim_reset(s) == 0);
    ENSURE(elbowsim_sim_time(s) == 0.0 && elbowsim_sim_step_count(s) == 0);
    ENSURE(record(s, N, b, &wb) == 0);
    ENSURE(wa == wb && wa > 80);
    ENSURE(memcmp(a, b, (N + 1) * 512 * sizeof *a) == 0);
    /* with inputs: reset clears them, setting them again reruns the same */
    int nrn = elbowsim_model_index(m, ELBOWSIM_NEURON, "triceps_mn");
    double push[3] = {0.0, -5.0, 0.0}, pt[3] = {0.0, -0.2, 0.0};
    ENSURE(elbowsim_sim_reset(s) == 0);
    ENSURE(elbowsim_sim_set_neuron_current(s, nrn, 30.0) == 0);
    ENSURE(elbowsim_sim_set_body_force(s, 1, pt, push) == 0);
    ENSURE(record(s, N, a, &wa) == 0);
    ENSURE(memcmp(a, b, (N + 1) * 512 * sizeof *a) != 0); /* the inputs did something */
    ENSURE(elbowsim_sim_reset(s) == 0);
    ENSURE(record(s, N, b, &wb) == 0); /* no inputs after reset: the first run again */
    ENSURE(elbowsim_sim_reset(s) == 0);
    double *c = calloc((N + 1) * 512, sizeof *c);
    int wc = 0;
    ENSURE(record(s, N, c, &wc) == 0);
    ENSURE(memcmp(b, c, (N + 1) * 512 * sizeof *b) == 0);
    ENSURE(elbowsim_sim_reset(s) == 0);
    ENSURE(elbowsim_sim_set_neuron_current(s, nrn, 30.0) == 0);
    ENSURE(elbowsim_sim_set_body_force(s, 1, pt, push) == 0);
    ENSURE(record(s, N, c, &wc) == 0);
    ENSURE(memcmp(a, c, (N + 1) * 512 * sizeof *a) == 0);
    /* two simulations of one model are independent and identical */
    elbowsim_sim *s2 = NULL;
    ENSURE(elbowsim_sim_create(m, &s2, NULL) == 0);
    ENSURE(elbowsim_sim_reset(s) == 0);
    ENSURE(record(s2, N, c, &wc) == 0);
    ENSURE(memcmp(b, c, (N + 1) * 512 * sizeof *b) == 0);
    free(a);
    free(b);
    free(c);
    elbowsim_sim_destroy(s2);
    elbowsim_sim_destroy(s);
    elbowsim_model_free(m);
    return 0;
}

/* the API's state formatted exactly as output.c's output_row prints a CSV row (the shortest
 * round-trip text of each double, output_format_row: equal text is equal doubles) */
static void api_row(const elbowsim_model *m, elbowsim_sim *s, char *out, size_t n) {
    ElbowState st;
    elbowsim_sim_state(s, &st);
    static double v[4096];
    int k = 0;
    double head[] = {st.time, RAD2DEG_(st.flexion), RAD2DEG_(st.pronation), RAD2DEG_(st.flexion_rate),
                     RAD2DEG_(st.pronation_rate), RAD2DEG_(st.forearm_elevation), st.residual_eq3,
                     st.residual_eq4, st.residual_eq5, st.residual_eq6};
    for (int j = 0; j < 10; j++) v[k++] = head[j];
    for (int i = 0; i < elbowsim_model_count(m, ELBOWSIM_LOAD); i++) {
        double f[3];
        elbowsim_sim_load_force(s, i, f);
        for (int j = 0; j < 3; j++) v[k++] = f[j];
    }
    static const int q[] = {ELBOWSIM_TENSION, ELBOWSIM_LENGTH, ELBOWSIM_SPEED, ELBOWSIM_ACTIVATION,
                            ELBOWSIM_VOLTAGE, ELBOWSIM_MOMENT_ARM_FLEXION, ELBOWSIM_MOMENT_ARM_PRONATION};
    for (int i = 0; i < elbowsim_model_count(m, ELBOWSIM_MUSCLE); i++)
        for (int j = 0; j < 7; j++) v[k++] = elbowsim_sim_muscle(s, q[j], i);
    v[k++] = st.kinetic_energy;
    v[k++] = st.potential_energy;
    v[k++] = st.work;
    v[k++] = st.energy_balance;
    if ((size_t)k * NUMFMT_MAX + 2 > n) {
        out[0] = '\0';
        return;
    }
    size_t len = output_format_row(v, k, out);
    out[len - 1] = '\0'; /* no newline: the caller compares a prefix of the CSV row */
}

/* runs the scene with run_scene (the CLI's driver) into a temporary root, then steps the
 * same scene through the API and compares every CSV row as text */
static int matches_csv(const char *scene, const char *duration) {
    char root[] = "/tmp/elbow_test_api_XXXXXX";
    ENSURE(mkdtemp(root) != NULL);
    char set_root[64], set_dur[64];
    snprintf(set_root, sizeof set_root, "output.root=%s", root);
    snprintf(set_dur, sizeof set_dur, "experiment.duration=%s", duration);
    const char *ov[] = {set_dur, "sweep=null", "output.record_every=1", "output.name=api", set_root};
    RunOptions opt = {scene, ov, 5, 0, 1, 1, 0, 0, 0, 0, 0, NULL, 0};
    RunResult res;
    ElbowError err = {0, ""};
    ENSURE(run_scene(&opt, &res, &err) == 0);
    char path[256];
    snprintf(path, sizeof path, "%s/api/timeseries.csv", root);
    FILE *f = fopen(path, "r");
    ENSURE(f);
    elbowsim_model *m = load(scene, ov, 5);
    ENSURE(m);
    elbowsim_sim *s = NULL;
    ENSURE(elbowsim_sim_create(m, &s, NULL) == 0);
    static char line[65536], mine[65536];
    ENSURE(fgets(line, sizeof line, f)); /* header */
    long rows = 0;
    while (fgets(line, sizeof line, f)) {
        if (rows) ENSURE(elbowsim_sim_step(s, 1) == 0);
        api_row(m, s, mine, sizeof mine);
        /* the API's columns are the CSV's leading ones (the joint-reaction columns that
         * follow are not in the public API) */
        size_t k = strlen(mine);
        if (k && mine[k - 1] == '\n') k--;
        if (strncmp(line, mine, k) != 0 || (line[k] != ',' && line[k] != '\n')) {
            fprintf(stderr, "%s row %ld differs:\n csv %s api %s", scene, rows, line, mine);
            return 1;
        }
        rows++;
    }
    fclose(f);
    ENSURE(rows == elbowsim_model_steps(m) + 1);
    elbowsim_sim_destroy(s);
    elbowsim_model_free(m);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", root);
    ENSURE(system(cmd) == 0);
    return 0;
}

static int test_api_matches_run_csv(void) {
    /* every shipped scene, 1 s of it, and the example's (its load step at 1 s) */
    static const char *const scenes[] = {"scenes/loads.yaml",          "scenes/loads_passive.yaml",
                                         "scenes/biceps_impulse.yaml", "scenes/biceps_impulse_gravity.yaml",
                                         "scenes/combined.yaml",       "scenes/elbow.yaml",
                                         "scenes/elbow_hill.yaml",     "scenes/pronation.yaml",
                                         "examples/hold_pose.yaml"};
    for (size_t i = 0; i < sizeof scenes / sizeof scenes[0]; i++)
        ENSURE(matches_csv(scenes[i], i + 1 == sizeof scenes / sizeof scenes[0] ? "1.2" : "1") == 0);
    return 0;
}

/* ------------------------------------------------------------------ misuse --- */

static int test_misuse(void) {
    const char *ov[] = {"experiment.duration=0.2", "sweep=null"};
    elbowsim_model *m = load("scenes/loads.yaml", ov, 2);
    ENSURE(m);
    elbowsim_sim *s = NULL, *ref = NULL;
    ElbowErrorInfo e;
    ENSURE(elbowsim_sim_create(NULL, &s, &e) == ELBOWSIM_ERR_ARGUMENT && s == NULL &&
           e.code == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_create(m, NULL, &e) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_create(m, &s, &e) == 0 && e.code == 0);
    ENSURE(elbowsim_sim_create(m, &ref, NULL) == 0);
    double nan = NAN, inf = INFINITY, ok3[3] = {0, -1, 0}, nan3[3] = {0, NAN, 0}, big3[3] = {2e5, 0, 0};
    /* NULL handles */
    ENSURE(elbowsim_sim_step(NULL, 1) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_reset(NULL) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(isnan(elbowsim_sim_time(NULL)) && elbowsim_sim_step_count(NULL) == -1);
    ENSURE(strcmp(elbowsim_sim_fault(NULL), "") == 0 && strcmp(elbowsim_sim_last_error(NULL), "") == 0);
    ENSURE(elbowsim_sim_set_neuron_current(NULL, 0, 1.0) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_set_excitation(NULL, 0, 0.5) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_set_load(NULL, 0, ok3) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_set_load_named(NULL, "weight", ok3) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_set_body_force(NULL, 1, ok3, ok3) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_clear_inputs(NULL) == ELBOWSIM_ERR_ARGUMENT);
    ElbowState st;
    double buf[16];
    ENSURE(elbowsim_sim_state(NULL, &st) == ELBOWSIM_ERR_ARGUMENT &&
           elbowsim_sim_state(s, NULL) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_muscles(NULL, ELBOWSIM_TENSION, buf, 16) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(isnan(elbowsim_sim_muscle(NULL, ELBOWSIM_TENSION, 0)));
    ENSURE(elbowsim_sim_neuron_voltages(NULL, buf, 16) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_load_force(NULL, 0, buf) == ELBOWSIM_ERR_ARGUMENT);
    elbowsim_sim_destroy(NULL);
    /* bad indices, NaN and out-of-range values: an error code and a reason */
    ENSURE(elbowsim_sim_step(s, -1) == ELBOWSIM_ERR_ARGUMENT &&
           strstr(elbowsim_sim_last_error(s), "negative"));
    ENSURE(elbowsim_sim_set_neuron_current(s, 9, 1.0) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(strstr(elbowsim_sim_last_error(s), "out of range") != NULL);
    ENSURE(elbowsim_sim_set_neuron_current(s, -1, 1.0) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_set_neuron_current(s, 0, nan) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_set_neuron_current(s, 0, inf) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_set_neuron_current(s, 0, 2e4) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_set_excitation(s, 9, 0.5) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_set_excitation(s, 0, nan) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_set_excitation(s, 0, 1.5) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_set_excitation(s, 0, -0.5) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_set_load(s, 1, ok3) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_set_load(s, 0, nan3) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_set_load(s, 0, big3) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_set_load_named(s, "palm", ok3) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(strstr(elbowsim_sim_last_error(s), "weight") != NULL); /* names the loads there are */
    ENSURE(elbowsim_sim_set_load_named(s, NULL, ok3) == ELBOWSIM_ERR_ARGUMENT);
    {
        /* a scene load on the fixed humerus cannot be driven either */
        const char *hov[] = {"experiment.duration=0.2", "sweep=null", "experiment.loads.weight.body=humerus"};
        elbowsim_model *mh = load("scenes/loads.yaml", hov, 3);
        elbowsim_sim *sh = NULL;
        if (mh && elbowsim_sim_create(mh, &sh, NULL) == 0) {
            ENSURE(elbowsim_sim_set_load(sh, 0, ok3) == ELBOWSIM_ERR_ARGUMENT);
            ENSURE(strstr(elbowsim_sim_last_error(sh), "humerus") != NULL);
        }
        elbowsim_sim_destroy(sh);
        elbowsim_model_free(mh);
    }
    ENSURE(elbowsim_sim_set_body_force(s, 4, ok3, ok3) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_set_body_force(s, 0, ok3, ok3) == ELBOWSIM_ERR_ARGUMENT); /* the fixed humerus */
    ENSURE(strstr(elbowsim_sim_last_error(s), "humerus") != NULL);
    ENSURE(elbowsim_sim_set_body_force(s, 1, NULL, ok3) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_set_body_force(s, 1, nan3, ok3) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_set_body_force(s, 1, ok3, nan3) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_muscles(s, ELBOWSIM_TENSION, buf, 8) == ELBOWSIM_ERR_ARGUMENT); /* 9 muscles */
    ENSURE(elbowsim_sim_muscles(s, (ElbowMuscleQuantity)99, buf, 16) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_muscles(s, ELBOWSIM_TENSION, NULL, 16) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(isnan(elbowsim_sim_muscle(s, ELBOWSIM_TENSION, 9)) &&
           isnan(elbowsim_sim_muscle(s, (ElbowMuscleQuantity)99, 0)));
    ENSURE(elbowsim_sim_neuron_voltages(s, buf, 8) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_load_force(s, 1, buf) == ELBOWSIM_ERR_ARGUMENT &&
           elbowsim_sim_load_force(s, 0, NULL) == ELBOWSIM_ERR_ARGUMENT);
    /* a good call clears the reason */
    ENSURE(elbowsim_sim_step(s, 0) == 0 && strcmp(elbowsim_sim_last_error(s), "") == 0);
    /* none of it changed the simulation: it steps bit-identically with one never misused */
    ENSURE(elbowsim_sim_step(s, 200) == 0 && elbowsim_sim_step(ref, 200) == 0);
    ElbowState a, b;
    elbowsim_sim_state(s, &a);
    elbowsim_sim_state(ref, &b);
    ENSURE(memcmp(&a, &b, sizeof a) == 0);
    ENSURE(strcmp(elbowsim_sim_fault(s), "") == 0 && !a.faulted);
    elbowsim_sim_destroy(s);
    elbowsim_sim_destroy(ref);
    elbowsim_model_free(m);
    return 0;
}

/* ------------------------------------------------------------------ inputs --- */

/* a neuron current through the API follows the neuron's exact solution
 * V = V_rest + I R (1 - e^{-t/tau}) (rest -100 mV, R = 1 MOhm, tau = 100 ms), and adds to
 * the scene's stimuli */
static int test_neuron_current(void) {
    const char *ov[] = {"experiment.duration=0.5"};
    elbowsim_model *m = load("scenes/biceps_impulse.yaml", ov, 1); /* 27 nA into the biceps neurons */
    ENSURE(m);
    elbowsim_sim *s = NULL;
    ENSURE(elbowsim_sim_create(m, &s, NULL) == 0);
    int tri = elbowsim_model_index(m, ELBOWSIM_NEURON, "triceps_mn");
    int bic = elbowsim_model_index(m, ELBOWSIM_NEURON, "biceps_radius_mn");
    ENSURE(elbowsim_sim_set_neuron_current(s, tri, 20.0) == 0);
    ENSURE(elbowsim_sim_set_neuron_current(s, bic, -7.0) == 0); /* 27 - 7 = 20 nA */
    ENSURE(elbowsim_sim_step(s, 300) == 0);
    double v[9];
    ENSURE(elbowsim_sim_neuron_voltages(s, v, 9) == 0);
    double expect = -100.0 + 20.0 * (1.0 - exp(-0.3 / 0.1));
    ENSURE_NEAR(v[tri], expect, 1e-9);
    ENSURE_NEAR(v[bic], expect, 1e-9);
    /* held until changed: 0 nA lets it decay with tau */
    ENSURE(elbowsim_sim_set_neuron_current(s, tri, 0.0) == 0);
    ENSURE(elbowsim_sim_step(s, 100) == 0);
    ENSURE(elbowsim_sim_neuron_voltages(s, v, 9) == 0);
    ENSURE_NEAR(v[tri], -100.0 + (expect + 100.0) * exp(-1.0), 1e-9);
    /* the muscle reads its neuron's voltage */
    int mu = elbowsim_model_index(m, ELBOWSIM_MUSCLE, "triceps");
    ENSURE_NEAR(elbowsim_sim_muscle(s, ELBOWSIM_VOLTAGE, mu), v[tri], 1e-12);
    elbowsim_sim_destroy(s);
    elbowsim_model_free(m);
    return 0;
}

/* steps a model n steps, its state into *st */
static int run_n(const elbowsim_model *m, int n, const double *load_force, const double *body_force,
                 const double *body_point, ElbowState *st) {
    elbowsim_sim *s = NULL;
    if (elbowsim_sim_create(m, &s, NULL)) return 1;
    if (load_force && elbowsim_sim_set_load_named(s, "weight", load_force)) return 1;
    if (body_force && elbowsim_sim_set_body_force(s, elbowsim_model_index(m, ELBOWSIM_BODY, "hand"),
                                                  body_point, body_force))
        return 1;
    if (elbowsim_sim_step(s, n)) return 1;
    elbowsim_sim_state(s, st);
    elbowsim_sim_destroy(s);
    return 0;
}

/* a load through the API equals the same load in the scene, bit for bit */
static int test_load_inputs_equal_scene_loads(void) {
    const char *two[] = {"experiment.duration=0.4", "sweep=null", "experiment.loads.weight.weight_kg=2"};
    const char *none[] = {"experiment.duration=0.4", "sweep=null", "experiment.loads.weight.weight_kg=0"};
    elbowsim_model *m2 = load("scenes/loads.yaml", two, 3), *m0 = load("scenes/loads.yaml", none, 3);
    ENSURE(m2 && m0);
    ElbowState scene2, scene0, api2, api0, body2;
    double w[3] = {0.0, 2.0 * -9.81, 0.0}, zero[3] = {0, 0, 0}, palm[3] = {0.0, -0.33, 0.01};
    ENSURE(run_n(m2, 400, NULL, NULL, NULL, &scene2) == 0);
    ENSURE(run_n(m0, 400, NULL, NULL, NULL, &scene0) == 0);
    ENSURE(run_n(m0, 400, w, NULL, NULL, &api2) == 0);    /* 0 kg scene + 2 kg through the API */
    ENSURE(run_n(m2, 400, zero, NULL, NULL, &api0) == 0); /* 2 kg scene, load set to 0 */
    ENSURE(run_n(m0, 400, NULL, w, palm, &body2) == 0);   /* a user force on the hand at the palm */
    ENSURE(memcmp(&scene2, &api2, sizeof scene2) == 0);
    ENSURE(memcmp(&scene0, &api0, sizeof scene0) == 0);
    ENSURE(memcmp(&scene2, &body2, sizeof scene2) == 0);
    ENSURE(scene2.flexion < scene0.flexion - 0.01); /* and the weight matters */
    /* the load's force reads back; NULL gives it back to the scene's profile */
    elbowsim_sim *s = NULL;
    ENSURE(elbowsim_sim_create(m2, &s, NULL) == 0);
    double f[3], up[3] = {1.0, 2.0, 3.0};
    ENSURE(elbowsim_sim_set_load(s, 0, up) == 0 && elbowsim_sim_step(s, 1) == 0);
    ENSURE(elbowsim_sim_load_force(s, 0, f) == 0 && f[0] == 1.0 && f[1] == 2.0 && f[2] == 3.0);
    ENSURE(elbowsim_sim_set_load(s, 0, NULL) == 0 && elbowsim_sim_step(s, 1) == 0);
    ENSURE(elbowsim_sim_load_force(s, 0, f) == 0 && f[0] == 0.0 && f[1] == w[1] && f[2] == 0.0);
    /* a body force removed: as if never set */
    ENSURE(elbowsim_sim_set_body_force(s, 2, palm, up) == 0 &&
           elbowsim_sim_set_body_force(s, 2, NULL, NULL) == 0);
    elbowsim_sim_destroy(s);
    elbowsim_model_free(m2);
    elbowsim_model_free(m0);
    return 0;
}

static int test_excitation_override(void) {
    const char *ov[] = {"experiment.duration=0.5", "sweep=null"};
    elbowsim_model *m = load("scenes/loads.yaml", ov, 2); /* hill-flv, flexors at 15 nA */
    ENSURE(m);
    elbowsim_sim *s = NULL;
    ENSURE(elbowsim_sim_create(m, &s, NULL) == 0);
    int tri = elbowsim_model_index(m, ELBOWSIM_MUSCLE, "triceps");
    int bra = elbowsim_model_index(m, ELBOWSIM_MUSCLE, "brachialis");
    ENSURE(elbowsim_sim_set_excitation(s, tri, 1.0) == 0);
    ENSURE(elbowsim_sim_muscle(s, ELBOWSIM_EXCITATION, tri) == 1.0); /* at once */
    ENSURE(elbowsim_sim_step(s, 200) == 0);
    ENSURE(elbowsim_sim_muscle(s, ELBOWSIM_EXCITATION, tri) == 1.0); /* held against the neuron */
    ENSURE(elbowsim_sim_muscle(s, ELBOWSIM_ACTIVATION, tri) > 0.95); /* activation followed */
    ENSURE(elbowsim_sim_muscle(s, ELBOWSIM_ACTIVATION, bra) < 0.5);
    ENSURE(elbowsim_sim_muscle(s, ELBOWSIM_TENSION, tri) > 500.0);
    /* cleared: back to its neuron (at rest, excitation 0) */
    ENSURE(elbowsim_sim_set_excitation(s, tri, ELBOWSIM_NO_OVERRIDE) == 0);
    ENSURE(elbowsim_sim_muscle(s, ELBOWSIM_EXCITATION, tri) == 0.0);
    ENSURE(elbowsim_sim_step(s, 1) == 0 && elbowsim_sim_muscle(s, ELBOWSIM_EXCITATION, tri) == 0.0);
    elbowsim_sim_destroy(s);
    elbowsim_model_free(m);
    /* linear-Hill: the override is the neural drive, read back as activation */
    m = load("scenes/biceps_impulse.yaml", ov, 1);
    ENSURE(m);
    ENSURE(elbowsim_sim_create(m, &s, NULL) == 0);
    tri = elbowsim_model_index(m, ELBOWSIM_MUSCLE, "triceps");
    ENSURE(elbowsim_sim_set_excitation(s, tri, 0.25) == 0 && elbowsim_sim_step(s, 10) == 0);
    ENSURE_NEAR(elbowsim_sim_muscle(s, ELBOWSIM_ACTIVATION, tri), 0.25, 1e-12);
    ENSURE(elbowsim_sim_clear_inputs(s) == 0 && elbowsim_sim_step(s, 1) == 0);
    ENSURE(elbowsim_sim_muscle(s, ELBOWSIM_ACTIVATION, tri) < 1e-6);
    elbowsim_sim_destroy(s);
    elbowsim_model_free(m);
    return 0;
}

/* a fault is reported, sticks until reset, and reset clears it */
static int test_fault(void) {
    const char *ov[] = {"experiment.duration=1", "sweep=null"};
    elbowsim_model *m = load("scenes/loads.yaml", ov, 2);
    ENSURE(m);
    elbowsim_sim *s = NULL;
    ENSURE(elbowsim_sim_create(m, &s, NULL) == 0);
    double huge[3] = {1e5, 1e5, 0}, pt[3] = {0.0, -0.2, 0.0};
    ENSURE(elbowsim_sim_set_body_force(s, elbowsim_model_index(m, ELBOWSIM_BODY, "ulna"), pt, huge) == 0);
    ENSURE(elbowsim_sim_step(s, 1000) == ELBOWSIM_ERR_SIM_FAULT);
    ElbowState st;
    elbowsim_sim_state(s, &st);
    ENSURE(st.faulted == 1);
    ENSURE(strstr(elbowsim_sim_fault(s), "Likely cause") != NULL);
    long at = elbowsim_sim_step_count(s);
    ENSURE(at < 1000);
    ENSURE(elbowsim_sim_step(s, 5) == ELBOWSIM_ERR_SIM_FAULT && elbowsim_sim_step_count(s) == at);
    ENSURE(elbowsim_sim_reset(s) == 0);
    ENSURE(strcmp(elbowsim_sim_fault(s), "") == 0 && elbowsim_sim_step(s, 10) == 0);
    elbowsim_sim_destroy(s);
    elbowsim_model_free(m);
    return 0;
}

/* warnings through the API: what the state counted, reset clears them, bad arguments */
static int test_warnings(void) {
    const char *ov[] = {"model.muscles.triceps.law=hill-flv",
                        "model.muscles.triceps.hill_flv.tendon_slack_length=2"};
    elbowsim_model *m = load("scenes/elbow.yaml", ov, 2);
    ENSURE(m);
    elbowsim_sim *s = NULL;
    ENSURE(elbowsim_sim_create(m, &s, NULL) == 0);
    for (int k = 0; k < ELBOWSIM_WARN_COUNT; k++) {
        ENSURE(elbowsim_sim_warning_count(s, (ElbowWarningKind)k) == 0);
        ENSURE(elbowsim_sim_warning_first_time(s, (ElbowWarningKind)k) == -1.0);
    }
    ENSURE(elbowsim_sim_step(s, 100) == 0);
    /* the hill-flv triceps with a 2 m tendon is slack every step */
    ENSURE(elbowsim_sim_warning_count(s, ELBOWSIM_WARN_TENDON_SLACK) == 100);
    ENSURE(elbowsim_sim_warning_first_time(s, ELBOWSIM_WARN_TENDON_SLACK) == 0.001);
    ENSURE(strcmp(elbowsim_warning_name(ELBOWSIM_WARN_STOP_IMPACT), "stop_impacts") == 0);
    ENSURE(elbowsim_warning_name(ELBOWSIM_WARN_COUNT) == NULL);
    ENSURE(elbowsim_sim_warning_count(s, ELBOWSIM_WARN_COUNT) == -1);
    ENSURE(elbowsim_sim_warning_count(NULL, ELBOWSIM_WARN_STOP_IMPACT) == -1);
    ENSURE(isnan(elbowsim_sim_warning_first_time(s, (ElbowWarningKind)-1)));
    ENSURE(elbowsim_sim_reset(s) == 0);
    ENSURE(elbowsim_sim_warning_count(s, ELBOWSIM_WARN_TENDON_SLACK) == 0);
    elbowsim_sim_destroy(s);
    elbowsim_model_free(m);
    return 0;
}

/* ------------------------------------------------------- API version 2 --- */

/* the CSV's printf format of a column (output.c's output_row) */

/* elbowsim_sim_record with record_every 7 over 0.5 s (500 steps, not a multiple of 7) gives
 * timeseries.csv: the header from elbowsim_model_column_name, every row printed alike */
static int test_record_matches_run_csv(void) {
    char root[] = "/tmp/elbow_test_api_XXXXXX";
    ENSURE(mkdtemp(root) != NULL);
    char set_root[64];
    snprintf(set_root, sizeof set_root, "output.root=%s", root);
    const char *ov[] = {"experiment.duration=0.5", "sweep=null", "output.record_every=7", "output.name=rec", set_root};
    RunOptions opt = {"scenes/loads.yaml", ov, 5, 0, 1, 1, 0, 0, 0, 0, 0, NULL, 0};
    RunResult res;
    ElbowError err = {0, ""};
    ENSURE(run_scene(&opt, &res, &err) == 0);
    elbowsim_model *m = load("scenes/loads.yaml", ov, 5);
    ENSURE(m);
    ENSURE(elbowsim_model_record_every(m) == 7 && elbowsim_model_record_every(NULL) == -1);
    int nc = elbowsim_model_column_count(m);
    ENSURE(nc == 10 + 3 * 1 + 7 * 9 + 4 + 3 * 7 + 4 + 2); /* + the joint reactions, the joints' work and balance */
    ENSURE(elbowsim_model_column_name(m, nc) == NULL && elbowsim_model_column_name(m, -1) == NULL &&
           elbowsim_model_column_count(NULL) == -1);
    long need = elbowsim_record_row_count(500, 7);
    ENSURE(need == 1 + 71 + 1);
    ENSURE(elbowsim_record_row_count(14, 7) == 3 && elbowsim_record_row_count(-1, 7) == -1 &&
           elbowsim_record_row_count(5, 0) == -1);
    double *rows = calloc((size_t)need * (size_t)nc, sizeof *rows);
    ENSURE(rows);
    elbowsim_sim *s = NULL;
    ENSURE(elbowsim_sim_create(m, &s, NULL) == 0);
    long got = -1;
    ENSURE(elbowsim_sim_record(s, 500, 7, rows, need - 1, &got) == ELBOWSIM_ERR_ARGUMENT && got == 0);
    ENSURE(elbowsim_sim_step_count(s) == 0); /* refused before stepping */
    ENSURE(elbowsim_sim_record(s, 500, 7, rows, need, &got) == 0 && got == need);
    ENSURE(elbowsim_sim_step_count(s) == 500);
    char path[256];
    snprintf(path, sizeof path, "%s/rec/timeseries.csv", root);
    FILE *f = fopen(path, "r");
    ENSURE(f);
    static char line[65536], mine[65536];
    ENSURE(fgets(line, sizeof line, f));
    size_t len = 0;
    for (int c = 0; c < nc; c++)
        len += (size_t)snprintf(mine + len, sizeof mine - len, "%s%s", c ? "," : "", elbowsim_model_column_name(m, c));
    snprintf(mine + len, sizeof mine - len, "\n");
    ENSURE(strcmp(line, mine) == 0);
    long r = 0;
    while (fgets(line, sizeof line, f)) {
        ENSURE(r < got);
        len = 0;
        mine[output_format_row(rows + r * nc, nc, mine)] = '\0';
        if (strcmp(line, mine) != 0) {
            fprintf(stderr, "row %ld differs:\n csv %s api %s", r, line, mine);
            return 1;
        }
        r++;
    }
    fclose(f);
    ENSURE(r == got);
    /* elbowsim_sim_row is the last row */
    double *last = calloc((size_t)nc, sizeof *last);
    ENSURE(last && elbowsim_sim_row(s, last, nc) == 0 && elbowsim_sim_row(s, last, nc - 1) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(memcmp(last, rows + (got - 1) * nc, (size_t)nc * sizeof *last) == 0);
    free(last);
    free(rows);
    elbowsim_sim_destroy(s);
    elbowsim_model_free(m);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", root);
    ENSURE(system(cmd) == 0);
    return 0;
}

/* the views follow the state (the getters' values, in degrees) and keep their address */
static int test_views(void) {
    const char *ov[] = {"experiment.duration=0.5", "sweep=null"};
    elbowsim_model *m = load("scenes/loads.yaml", ov, 2);
    ENSURE(m);
    elbowsim_sim *s = NULL;
    ENSURE(elbowsim_sim_create(m, &s, NULL) == 0);
    int n = -1;
    const double *t = elbowsim_sim_view(s, ELBOWSIM_VIEW_TIME, &n);
    ENSURE(t && n == 1);
    const double *q = elbowsim_sim_view(s, ELBOWSIM_VIEW_Q_DEG, &n);
    ENSURE(q && n == 2);
    const double *qd = elbowsim_sim_view(s, ELBOWSIM_VIEW_QDOT_DEG_S, &n);
    ENSURE(qd && n == 2);
    const double *ten = elbowsim_sim_view(s, ELBOWSIM_VIEW_MUSCLE + ELBOWSIM_TENSION, &n);
    ENSURE(ten && n == 9);
    ENSURE(elbowsim_sim_view(s, 3, &n) == NULL && n == 0);
    ENSURE(elbowsim_sim_view(s, ELBOWSIM_VIEW_MUSCLE + 8, NULL) == NULL);
    ENSURE(elbowsim_sim_view(NULL, ELBOWSIM_VIEW_TIME, &n) == NULL && n == 0);
    ENSURE(elbowsim_sim_set_neuron_current(s, elbowsim_model_index(m, ELBOWSIM_NEURON, "biceps_radius_mn"), 27.0) == 0);
    for (int pass = 0; pass < 2; pass++) {
        ENSURE(elbowsim_sim_step(s, 123) == 0);
        ElbowState st;
        elbowsim_sim_state(s, &st);
        ENSURE(*t == st.time && q[0] == RAD2DEG_(st.flexion) && q[1] == RAD2DEG_(st.pronation));
        ENSURE(qd[0] == RAD2DEG_(st.flexion_rate) && qd[1] == RAD2DEG_(st.pronation_rate));
        for (int k = 0; k < 8; k++) {
            const double *v = elbowsim_sim_view(s, ELBOWSIM_VIEW_MUSCLE + k, NULL);
            for (int i = 0; i < 9; i++) ENSURE(v[i] == elbowsim_sim_muscle(s, (ElbowMuscleQuantity)k, i));
        }
        ENSURE(elbowsim_sim_reset(s) == 0);
        ENSURE(elbowsim_sim_view(s, ELBOWSIM_VIEW_Q_DEG, NULL) == q && *t == 0.0); /* same address */
        ENSURE(elbowsim_sim_set_neuron_current(s, 0, 27.0) == 0);
    }
    ENSURE(elbowsim_sim_set_excitation(s, 0, 0.75) == 0 && ten == elbowsim_sim_view(s, ELBOWSIM_VIEW_MUSCLE, NULL));
    ENSURE(elbowsim_sim_view(s, ELBOWSIM_VIEW_MUSCLE + ELBOWSIM_EXCITATION, NULL)[0] ==
           elbowsim_sim_muscle(s, ELBOWSIM_EXCITATION, 0)); /* refreshed by the input setter */
    elbowsim_sim_destroy(s);
    elbowsim_model_free(m);
    return 0;
}

/* elbowsim_model_moment_arms prints, rounded as the CLI does, the CLI's table */
static int test_moment_arms_match_table(void) {
    elbowsim_model *m = load("scenes/elbow.yaml", NULL, 0);
    ENSURE(m);
    ElbowModel cm;
    ElbowError err = {0, ""};
    ENSURE(run_load_model("scenes/elbow.yaml", NULL, 0, &cm, &err) == 0);
    for (int c = 0; c < 2; c++) {
        double step = c ? 7.5 : 5.0;
        static char table[65536], mine[65536];
        FILE *f = fmemopen(table, sizeof table, "w");
        ENSURE(f && run_moment_arm_table(&cm, c, step, f, &err) == 0);
        fclose(f);
        long rows = 0;
        ElbowErrorInfo e;
        ENSURE(elbowsim_model_moment_arms(m, (ElbowCoordinate)c, step, NULL, NULL, 0, &rows, &e) == 0 && rows > 5);
        double *ang = calloc((size_t)rows, sizeof *ang), *arms = calloc((size_t)rows * 9, sizeof *arms);
        ENSURE(ang && arms);
        long again = 0;
        ENSURE(elbowsim_model_moment_arms(m, (ElbowCoordinate)c, step, ang, arms, rows, &again, &e) == 0 && again == rows);
        /* the table's data rows (after the comment and the header) */
        const char *p = strchr(strchr(table, '\n') + 1, '\n') + 1;
        size_t len = 0;
        for (long r = 0; r < rows; r++) {
            len += (size_t)snprintf(mine + len, sizeof mine - len, "%.1f", ang[r]);
            for (int i = 0; i < 9; i++) len += (size_t)snprintf(mine + len, sizeof mine - len, ",%.4f", arms[r * 9 + i]);
            len += (size_t)snprintf(mine + len, sizeof mine - len, "\n");
        }
        ENSURE(strcmp(p, mine) == 0);
        free(ang);
        free(arms);
    }
    long rows = 0;
    ElbowErrorInfo e;
    ENSURE(elbowsim_model_moment_arms(m, ELBOWSIM_COORD_FLEXION, 0.0, NULL, NULL, 0, &rows, &e) == ELBOWSIM_ERR_ARGUMENT &&
           strstr(e.message, "step_deg") != NULL);
    ENSURE(elbowsim_model_moment_arms(m, ELBOWSIM_COORD_FLEXION, NAN, NULL, NULL, 0, &rows, &e) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_model_moment_arms(m, (ElbowCoordinate)2, 5, NULL, NULL, 0, &rows, &e) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_model_moment_arms(NULL, ELBOWSIM_COORD_FLEXION, 5, NULL, NULL, 0, &rows, NULL) == ELBOWSIM_ERR_ARGUMENT);
    model_free(&cm);
    elbowsim_model_free(m);
    return 0;
}

static int test_render_rgb(void) {
    elbowsim_model *m = load("scenes/elbow.yaml", NULL, 0);
    ENSURE(m);
    elbowsim_sim *s = NULL;
    ENSURE(elbowsim_sim_create(m, &s, NULL) == 0);
    enum { W = 160, H = 120 };
    static unsigned char a[W * H * 3], b[W * H * 3];
    ENSURE(elbowsim_sim_render(s, W, H, "back", a, sizeof a) == ELBOWSIM_ERR_ARGUMENT &&
           strstr(elbowsim_sim_last_error(s), "back") != NULL);
    ENSURE(elbowsim_sim_render(s, W, H, "side", a, sizeof a - 1) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_render(s, 8, H, "side", a, sizeof a) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_render(NULL, W, H, "side", a, sizeof a) == ELBOWSIM_ERR_ARGUMENT);
    int rc = elbowsim_sim_render(s, W, H, "side", a, sizeof a);
#ifdef ELBOW_TEST_NO_RENDER
    ENSURE(rc == ELBOWSIM_ERR_RENDER);
#else
    ENSURE(rc == 0);
    long drawn = 0;
    for (long i = 0; i < W * H; i++) drawn += memcmp(a + 3 * i, a, 3) != 0;
    ENSURE(drawn > W * H / 100); /* the arm on the background */
    ENSURE(elbowsim_sim_render(s, W, H, "side", b, sizeof b) == 0 && memcmp(a, b, sizeof a) == 0);
    ENSURE(elbowsim_sim_render(s, W, H, "front", b, sizeof b) == 0 && memcmp(a, b, sizeof a) != 0);
    ENSURE(elbowsim_sim_render(s, W, H, NULL, b, sizeof b) == 0);
#endif
    (void)rc;
    elbowsim_sim_destroy(s);
    elbowsim_model_free(m);
    return 0;
}

/* two simulations stepped in two threads give what each gives alone */
#include <pthread.h>
typedef struct {
    elbowsim_sim *s;
    int rc;
} StepJob;
static void *step_job(void *p) {
    StepJob *j = p;
    j->rc = elbowsim_thread_init() || elbowsim_sim_step(j->s, 3000);
    return NULL;
}
static int test_threads(void) {
    elbowsim_model *m = load("scenes/elbow.yaml", NULL, 0);
    ENSURE(m && elbowsim_thread_init() == 0 && elbowsim_thread_init() == 0);
    elbowsim_sim *ref[2], *par[2];
    for (int k = 0; k < 2; k++) {
        ENSURE(elbowsim_sim_create(m, &ref[k], NULL) == 0 && elbowsim_sim_create(m, &par[k], NULL) == 0);
        ENSURE(elbowsim_sim_set_neuron_current(ref[k], 0, 10.0 + 17.0 * k) == 0);
        ENSURE(elbowsim_sim_set_neuron_current(par[k], 0, 10.0 + 17.0 * k) == 0);
        ENSURE(elbowsim_sim_step(ref[k], 3000) == 0);
    }
    pthread_t th[2];
    StepJob jobs[2] = {{par[0], -1}, {par[1], -1}};
    for (int k = 0; k < 2; k++) ENSURE(pthread_create(&th[k], NULL, step_job, &jobs[k]) == 0);
    for (int k = 0; k < 2; k++) ENSURE(pthread_join(th[k], NULL) == 0 && jobs[k].rc == 0);
    for (int k = 0; k < 2; k++) {
        ElbowState a, b;
        elbowsim_sim_state(ref[k], &a);
        elbowsim_sim_state(par[k], &b);
        ENSURE(a.flexion == b.flexion && a.pronation == b.pronation && a.kinetic_energy == b.kinetic_energy);
        elbowsim_sim_destroy(ref[k]);
        elbowsim_sim_destroy(par[k]);
    }
    elbowsim_model_free(m);
    return 0;
}

/* elbowsim_sims_step: six simulations of two models with different inputs on 1, 2 and 4
 * threads give, each, the rows of stepping it alone, bit for bit; a faulting one is reported
 * and does not stop the others; bad arguments step nothing */
static int test_sims_step(void) {
    const char *hov[] = {"model.muscle_defaults.law=hill-flv"};
    elbowsim_model *m[2] = {load("scenes/elbow.yaml", NULL, 0), load("scenes/elbow.yaml", hov, 1)};
    ENSURE(m[0] && m[1]);
    const int n = 6, nc = elbowsim_model_column_count(m[0]);
    ENSURE(nc == elbowsim_model_column_count(m[1]));
    double *ref = calloc((size_t)n * (size_t)nc, sizeof *ref), *got = calloc((size_t)nc, sizeof *got);
    ENSURE(ref && got);
    elbowsim_sim *s[6];
    for (int k = 0; k < n; k++) { /* the reference: each alone, in this thread */
        ENSURE(elbowsim_sim_create(m[k % 2], &s[k], NULL) == 0);
        ENSURE(elbowsim_sim_set_neuron_current(s[k], 0, 5.0 * k) == 0);
        ENSURE(elbowsim_sim_step(s[k], 1500) == 0);
        ENSURE(elbowsim_sim_row(s[k], ref + (size_t)k * nc, nc) == 0);
    }
    ENSURE(memcmp(ref, ref + (size_t)2 * nc, (size_t)nc * sizeof *ref) != 0); /* inputs differ */
    const int threads[3] = {1, 2, 4};
    for (int t = 0; t < 3; t++) {
        for (int k = 0; k < n; k++) {
            ENSURE(elbowsim_sim_reset(s[k]) == 0);
            ENSURE(elbowsim_sim_set_neuron_current(s[k], 0, 5.0 * k) == 0);
        }
        ENSURE(elbowsim_sims_step(s, n, 1500, threads[t]) == 0);
        for (int k = 0; k < n; k++) {
            ENSURE(elbowsim_sim_step_count(s[k]) == 1500);
            ENSURE(elbowsim_sim_row(s[k], got, nc) == 0);
            ENSURE(memcmp(got, ref + (size_t)k * nc, (size_t)nc * sizeof *got) == 0);
        }
    }
    /* a fault in one: the others still step */
    for (int k = 0; k < n; k++) ENSURE(elbowsim_sim_reset(s[k]) == 0);
    double huge[3] = {1e5, 1e5, 0}, pt[3] = {0.0, -0.2, 0.0};
    ENSURE(elbowsim_sim_set_body_force(s[3], elbowsim_model_index(m[1], ELBOWSIM_BODY, "ulna"), pt, huge) == 0);
    ENSURE(elbowsim_sims_step(s, n, 200, 3) == ELBOWSIM_ERR_SIM_FAULT);
    ENSURE(elbowsim_sim_fault(s[3])[0] != '\0');
    for (int k = 0; k < n; k++)
        if (k != 3) ENSURE(elbowsim_sim_step_count(s[k]) == 200 && elbowsim_sim_fault(s[k])[0] == '\0');
    /* misuse: nothing is stepped */
    elbowsim_sim *dup[2] = {s[0], s[0]}, *nul[2] = {s[0], NULL};
    ENSURE(elbowsim_sims_step(dup, 2, 10, 2) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sims_step(nul, 2, 10, 2) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sims_step(s, n, 10, 0) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sims_step(s, n, -1, 1) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sims_step(NULL, 1, 10, 1) == ELBOWSIM_ERR_ARGUMENT);
    ENSURE(elbowsim_sim_step_count(s[0]) == 200);
    ENSURE(elbowsim_sims_step(s, 0, 10, 2) == 0);
    for (int k = 0; k < n; k++) elbowsim_sim_destroy(s[k]);
    free(ref);
    free(got);
    elbowsim_model_free(m[0]);
    elbowsim_model_free(m[1]);
    return 0;
}

TEST_MAIN(test_version, test_load_error_fields, test_model_queries, test_reset_is_bit_identical, test_api_matches_run_csv, test_misuse, test_neuron_current, test_load_inputs_equal_scene_loads, test_excitation_override, test_fault, test_warnings, test_record_matches_run_csv, test_views, test_moment_arms_match_table, test_render_rgb, test_threads, test_sims_step)
