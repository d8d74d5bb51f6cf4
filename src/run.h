/* The run driver shared by the CLI, the tests and the benchmarks:
 * scene -> model -> state -> step loop -> output folder. */
#ifndef ELBOW_RUN_H
#define ELBOW_RUN_H

#include "errors.h"
#include "model.h"
#include "sim.h"

typedef struct {
    const char *scene_path;
    const char *const *overrides; /* "--set" assignments, applied in order */
    int noverrides;
    int force;                    /* replace an existing run folder */
    int quiet;                    /* no progress or summary on stdout */
    int write_output;             /* 0 = simulate only (tests, benchmarks) */
    int frames;                   /* 1 = render PNG frames even if render.enabled is false */
    int video;                    /* 1 = frames + frames.mp4 (ffmpeg) */
    int plots;                    /* 1 = PNG figures of the run next to its CSV */
    int allow_large;              /* 1 = run even if the estimated output exceeds the free space */
} RunOptions;

#define RUN_MAX_REPORTED_MUSCLES 64

typedef struct {
    char out_dir[ELBOW_PATH_MAX + 160]; /* where the run folder ended up ("" if none) */
    long steps;
    double sim_time;              /* [s] */
    double setup_seconds;         /* parse + meshes + ODE build */
    double wall_seconds;          /* step loop */
    double final_flexion, final_pronation; /* [rad] */
    double final_elevation;       /* [rad] forearm above the horizontal at the end */
    double final_flexion_rate;    /* [rad/s] */
    double final_tension[RUN_MAX_REPORTED_MUSCLES]; /* [N] muscle tensions at the end */
    double max_residual;          /* [m] worst of eqs. 3-5 over the run */
    double max_axial;             /* [rad] worst |eq. 6| over the run */
    long frames;                  /* PNG frames written */
    double min_flexion, max_flexion;     /* [rad] over the run */
    double min_pronation, max_pronation; /* [rad] over the run */
    double peak_tension[RUN_MAX_REPORTED_MUSCLES]; /* [N] largest tension of each muscle */
} RunResult;

/* runs a scene end to end; returns 0 or an ELBOW_EXIT_* code with err filled */
int run_scene(const RunOptions *opt, RunResult *res, ElbowError *err);
/* loads and finalizes a scene into m (model_init is done here); for check and tests */
int run_load_model(const char *scene, const char *const *overrides, int noverrides,
                   ElbowModel *m, ElbowError *err);
/* installs SIGINT/SIGTERM handlers that make the loop stop cleanly */
void run_install_signal_handlers(void);
/* nonzero once SIGINT or SIGTERM arrived */
int run_interrupted(void);

double run_now_seconds(void);
/* the moment-arm table as numbers: row r holds q_rad[r] [rad] (the coordinate, from its lower
 * limit in steps of step_deg up to its upper limit, the other held at its initial value) and
 * arms[r * nmuscles + i] [m] of muscle i. Returns the row count (with q_rad or arms NULL:
 * the count only, nothing simulated), fills at most capacity rows, or -code on error. The
 * table below prints these numbers. */
long run_moment_arms(const ElbowModel *m, int coordinate, double step_deg, double *q_rad, double *arms,
                     long capacity, ElbowError *err);
/* prints the moment arm [m] of every muscle over the range of one coordinate (the other
 * held at its initial value) as CSV */
int run_moment_arm_table(const ElbowModel *m, int coordinate, double step_deg, FILE *f, ElbowError *err);

#endif
