/* elbow_step_rate: steps per second of one scene, for bench/vs_mujoco.sh and callgrind (issue 16).
 *
 *   build/bench/elbow_step_rate [--steps N] [--profile] [--eager] [--muscles N [--copies-of NAME]]
 *                               [SCENE] [--set key=value ...]
 *
 * Loads SCENE (default scenes/elbow.yaml), builds a fresh simulation and times N calls of
 * sim_step (default 1,000,000, as the MuJoCo harness in bench/mujoco does), printing
 *   steps=N wall_s=... steps_per_s=... us_per_step=... final_flexion_rad=...
 * Only the step loop is timed (not loading). The loop is the function step_loop, so
 * `valgrind --tool=callgrind --toggle-collect=step_loop` counts the instructions of the steps
 * alone; bench/vs_mujoco.sh divides them by N. --profile also prints sim_step's own per-stage
 * times (SimState.profile_on, sim.h). The steps are those of `elbowsim run` between recorded rows
 * (SimState.lazy_readout); --eager also computes the energies and reactions every step.
 * --muscles N replaces the muscles by N cyclic copies of them (forces scaled by 9/N), or with
 * --copies-of NAME by N copies of that one muscle (forces scaled by 1/N): the step's growth with
 * the muscle count (issue 16 item 5; bench/results.md). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"
#include <time.h>

#include "run.h"
#include "sim.h"

#ifndef ELBOW_SOURCE_DIR
#define ELBOW_SOURCE_DIR "."
#endif

static double now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* m's muscles -> n copies, cyclic over the first `pool` muscles, forces scaled by `scale` so that
 * the arm moves about as with the original muscles (as elbow_bench's growth section) */
static int grow_muscles(ElbowModel *m, int n, int pool, double scale) {
    MuscleDef *src = malloc((size_t)pool * sizeof *src), *d = NULL;
    if (!src) return 1;
    memcpy(src, m->muscles, (size_t)pool * sizeof *src);
    if (!(d = realloc(m->muscles, (size_t)n * sizeof *d))) {
        free(src);
        return 1;
    }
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
    return 0;
}

/* the timed loop; not inlined so that callgrind can collect it alone */
__attribute__((noinline)) long step_loop(SimState *s, long n);
__attribute__((noinline)) long step_loop(SimState *s, long n) {
    long k = 0;
    for (; k < n; k++)
        if (sim_step(s)) break;
    return k;
}

int main(int argc, char **argv) {
    long nsteps = 1000000;
    int profile = 0, eager = 0, grow = 0;
    const char *grow_one = NULL;
    const char *scene = ELBOW_SOURCE_DIR "/scenes/elbow.yaml";
    const char *ov[64];
    int nov = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--steps") && i + 1 < argc) nsteps = atol(argv[++i]);
        else if (!strcmp(argv[i], "--profile")) profile = 1;
        else if (!strcmp(argv[i], "--eager")) eager = 1;
        else if (!strcmp(argv[i], "--muscles") && i + 1 < argc) grow = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--copies-of") && i + 1 < argc) grow_one = argv[++i];
        else if (!strcmp(argv[i], "--set") && i + 1 < argc && nov < 64) ov[nov++] = argv[++i];
        else if (argv[i][0] != '-') scene = argv[i];
        else {
            fprintf(stderr, "usage: %s [--steps N] [--profile] [--eager] [SCENE] [--set key=value ...]\n", argv[0]);
            return 2;
        }
    }
    ElbowModel *m = calloc(1, sizeof *m);
    ElbowError err = {0, ""};
    if (!m || run_load_model(scene, ov, nov, m, &err)) {
        fprintf(stderr, "elbow_step_rate: %s\n", m ? err.msg : "out of memory");
        return err.code ? err.code : 1;
    }
    if (grow > 0) {
        int one = grow_one ? model_find_muscle(m, grow_one) : -1;
        if (grow_one && one < 0) {
            fprintf(stderr, "elbow_step_rate: no muscle '%s'\n", grow_one);
            return 2;
        }
        if (one >= 0) m->muscles[0] = m->muscles[one];
        if (grow_muscles(m, grow, one >= 0 ? 1 : m->nmuscles, one >= 0 ? 1.0 / grow : 9.0 / grow)) return 1;
    }
    SimState *s = sim_create(m, &err);
    if (!s) {
        fprintf(stderr, "elbow_step_rate: %s\n", err.msg);
        return err.code ? err.code : 1;
    }
    s->profile_on = profile;
    /* as `elbowsim run` steps between recorded rows: the readout quantities (energies,
     * elevation, reactions) are left to sim_measure_derived; --eager computes them every step */
    s->lazy_readout = !eager;
    double t0 = now_s();
    long done = step_loop(s, nsteps);
    double wall = now_s() - t0;
    printf("steps=%ld wall_s=%.4f steps_per_s=%.0f us_per_step=%.4f final_flexion_rad=%.17g\n", done, wall,
           (double)done / wall, 1e6 * wall / (double)done, s->flexion);
    if (profile) {
        printf("stages_us_per_step");
        for (int j = 0; j < SIM_STAGE_COUNT; j++)
            printf(" %s=%.4f", sim_stage_names[j],
                   1e6 * s->profile.seconds[j] / (double)(s->profile.count[j] ? s->profile.count[j] : 1));
        printf("\n");
    }
    int rc = s->fault ? ELBOW_EXIT_SIM_FAULT : 0;
    if (rc) fprintf(stderr, "elbow_step_rate: %s\n", s->fault_msg);
    sim_destroy(s);
    model_free(m);
    free(m);
    return rc;
}
