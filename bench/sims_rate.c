/* elbow_sims_rate: throughput of many simulations at once against the thread count (issue 16).
 *
 *   build/bench/elbow_sims_rate [--sims K] [--steps N] [--rounds R] [--threads 1,2,4] [SCENE]
 *
 * K independent simulations of SCENE (default scenes/elbow.yaml; K default 8, each with its
 * own neuron current so that they differ) are stepped N steps each (default 20,000) by
 * elbowsim_sims_step on T threads, for each T of the list; the thread counts alternate within
 * each of R rounds (default 3) so that a change of the machine's load hits them alike. Prints,
 * per T, the median over rounds of the total steps per wall second (K N / wall) and its ratio to
 * T = 1, and checks that every T gave each simulation the same final state as T = 1. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "elbowsim/elbowsim.h"

#ifndef ELBOW_SOURCE_DIR
#define ELBOW_SOURCE_DIR "."
#endif

static double now_s(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv) {
    int nsims = 8, rounds = 3, nthr = 0, thr[16];
    long nsteps = 20000;
    const char *scene = ELBOW_SOURCE_DIR "/scenes/elbow.yaml", *list = "1,2,4";
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--sims") && i + 1 < argc) nsims = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--steps") && i + 1 < argc) nsteps = atol(argv[++i]);
        else if (!strcmp(argv[i], "--rounds") && i + 1 < argc) rounds = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--threads") && i + 1 < argc) list = argv[++i];
        else if (argv[i][0] != '-') scene = argv[i];
        else {
            fprintf(stderr, "usage: %s [--sims K] [--steps N] [--rounds R] [--threads 1,2,4] [SCENE]\n", argv[0]);
            return 2;
        }
    }
    for (const char *p = list; *p && nthr < 16;) {
        thr[nthr++] = atoi(p);
        p = strchr(p, ',');
        if (!p) break;
        p++;
    }
    if (nsims < 1 || nsims > 1024 || nsteps < 1 || rounds < 1 || rounds > 64 || nthr < 1) return 2;
    elbowsim_model *m = NULL;
    ElbowErrorInfo e;
    if (elbowsim_model_load(scene, NULL, 0, &m, &e)) {
        fprintf(stderr, "elbow_sims_rate: %s\n", e.message);
        return 1;
    }
    elbowsim_sim **s = calloc((size_t)nsims, sizeof *s);
    double *ref = calloc((size_t)nsims, sizeof *ref), *rate = calloc((size_t)nthr * (size_t)rounds, sizeof *rate);
    if (!s || !ref || !rate) return 1;
    for (int k = 0; k < nsims; k++)
        if (elbowsim_sim_create(m, &s[k], &e)) {
            fprintf(stderr, "elbow_sims_rate: %s\n", e.message);
            return 1;
        }
    int mismatch = 0, fault = 0;
    for (int r = 0; r < rounds; r++)
        for (int j = 0; j < nthr; j++) {
            int t = (r % 2) ? thr[nthr - 1 - j] : thr[j]; /* the order flips every round */
            int jj = (r % 2) ? nthr - 1 - j : j;
            for (int k = 0; k < nsims; k++) {
                elbowsim_sim_reset(s[k]);
                elbowsim_sim_set_neuron_current(s[k], 0, 20.0 + 0.5 * k);
            }
            double t0 = now_s();
            if (elbowsim_sims_step(s, nsims, nsteps, t)) fault = 1;
            rate[jj * rounds + r] = (double)nsims * (double)nsteps / (now_s() - t0);
            for (int k = 0; k < nsims; k++) {
                ElbowState st;
                elbowsim_sim_state(s[k], &st);
                if (r == 0 && jj == 0) ref[k] = st.flexion;
                else if (memcmp(&st.flexion, &ref[k], sizeof ref[k])) mismatch = 1;
            }
        }
    printf("# %d simulations x %ld steps of %s, %d rounds, medians\n", nsims, nsteps, scene, rounds);
    double base = 0;
    for (int j = 0; j < nthr; j++) {
        qsort(rate + j * rounds, (size_t)rounds, sizeof *rate, cmp);
        double med = rate[j * rounds + rounds / 2];
        if (j == 0) base = med;
        printf("threads=%d total_steps_per_s=%.0f vs_threads_%d=%.2f (rounds %.0f..%.0f)\n", thr[j], med, thr[0],
               med / base, rate[j * rounds], rate[j * rounds + rounds - 1]);
    }
    printf("same final state on every thread count: %s%s\n", mismatch ? "NO" : "yes", fault ? " (a simulation FAULTED)" : "");
    for (int k = 0; k < nsims; k++) elbowsim_sim_destroy(s[k]);
    elbowsim_model_free(m);
    free(s);
    free(ref);
    free(rate);
    return mismatch || fault;
}
