/* elbowsim.h: the public C API of elbowsim, the contract for a Python binding (cffi or
 * CPython) and for other programs. Build against the installed library with
 *     cc prog.c $(pkg-config --cflags --libs elbowsim)
 *
 * Handles are opaque; only plain C types cross this interface (no ODE, libfyaml or internal
 * struct). Units are SI unless a name says otherwise: m, kg, s, N, rad, J; neuron currents
 * in nA, membrane voltages in mV. Frames (see the scene reference): the reference frame of
 * the meshes (x anterior, y superior, z lateral, origin on the flexion axis) for points on
 * bodies, the world frame for forces. Flexion 0 = full extension, > 0 flexed; pronation
 * 0 = neutral, > 0 pronated.
 *
 * Errors. Every function that can fail returns an int: ELBOWSIM_OK (0) or one of the
 * ELBOWSIM_ERR_* codes below (the CLI's exit codes). Misuse (a NULL handle or pointer, an
 * index out of range, a NaN or out-of-range input) returns ELBOWSIM_ERR_ARGUMENT and never
 * crashes or changes the simulation; the reason of a call on a (non-const) simulation is in
 * elbowsim_sim_last_error(). Loading fills an ElbowErrorInfo. Getters of a single value
 * return NaN (doubles) or -1 (ints) for a NULL handle or a bad index.
 *
 * Threads: loading, creating, resetting and destroying share ODE's global initialisation
 * count: make those calls from one thread at a time (hold one lock around each). Different
 * simulations may be stepped (elbowsim_sim_step, elbowsim_sim_record) in different threads
 * at the same time once each of those threads called elbowsim_thread_init (every simulation
 * has its own ODE threading implementation, so no stepping state is shared). One
 * simulation is never used by two threads at once.
 *
 * Lifetimes: strings returned by the model getters live as long as the model; strings of a
 * simulation until the next call on it. Arrays are copied into the caller's buffers, except
 * the views of elbowsim_sim_view, which live as long as the simulation.
 */
#ifndef ELBOWSIM_H
#define ELBOWSIM_H

#ifdef __cplusplus
extern "C" {
#endif

#if defined(__GNUC__)
#define ELBOW_API __attribute__((visibility("default")))
#else
#define ELBOW_API
#endif

/* the interface revision: bumped whenever a declaration below changes */
#define ELBOWSIM_API_VERSION 3

/* return codes (equal to the CLI's exit codes) */
enum {
    ELBOWSIM_OK = 0,
    ELBOWSIM_ERR_INTERNAL = 1,  /* a bug or out of memory */
    ELBOWSIM_ERR_ARGUMENT = 2,  /* bad call: NULL handle, index out of range, NaN input */
    ELBOWSIM_ERR_SCENE = 3,     /* scene file: syntax, unknown key, wrong type, bad value */
    ELBOWSIM_ERR_MESH = 4,      /* mesh file missing, unreadable, not a closed solid */
    ELBOWSIM_ERR_GEOMETRY = 5,  /* the joints described cannot form the elbow mechanism */
    ELBOWSIM_ERR_SIM_FAULT = 6, /* the state became non-finite or exploded: see the fault */
    ELBOWSIM_ERR_OUTPUT = 7,    /* output folder */
    ELBOWSIM_ERR_RENDER = 8     /* offscreen rendering or plotting */
};

/* where and why loading failed. The internal messages read "file:line:col: key: what was
 * expected"; the parts found are split out, the whole text is always in message. */
typedef struct ElbowErrorInfo {
    int code;           /* ELBOWSIM_* code, 0 = no error */
    char file[1024];    /* file the error is in, "" if none was named */
    int line;           /* 1-based line in file, 0 = not known */
    int column;         /* 1-based column in file, 0 = not known */
    char key[256];      /* dotted scene key, e.g. "experiment.timestep", "" if none */
    char message[2048]; /* the full message */
} ElbowErrorInfo;

typedef struct elbowsim_model elbowsim_model; /* a loaded, validated scene: constant */
typedef struct elbowsim_sim elbowsim_sim;     /* a simulation of a model: the changing state */

/* "0.1.0": the library's version (the CLI's --version) */
ELBOW_API const char *elbowsim_version(void);

/* ------------------------------------------------------------------- model --- */

/* loads a scene file with its includes, applies the `--set`-style overrides in order
 * ("experiment.duration=2", values parsed as YAML; overrides may be NULL if noverrides is
 * 0), validates it and loads its meshes. On success *out is a new model (free it with
 * elbowsim_model_free) and err->code is 0; otherwise *out is NULL, err is filled (err may
 * be NULL) and the code is returned. */
ELBOW_API int elbowsim_model_load(const char *scene_path, const char *const *overrides, int noverrides,
                                  elbowsim_model **out, ElbowErrorInfo *err);
/* frees a model (NULL is a no-op); every simulation of it must be destroyed first */
ELBOW_API void elbowsim_model_free(elbowsim_model *model);

/* the kinds of named things in a model */
typedef enum {
    ELBOWSIM_BODY = 0,   /* rigid bodies (humerus, ulna, radius, hand, ...) */
    ELBOWSIM_MUSCLE = 1, /* muscles */
    ELBOWSIM_NEURON = 2, /* motor neurons */
    ELBOWSIM_LOAD = 3    /* external loads named in the scene (experiment.loads) */
} ElbowKind;

/* how many things of a kind the model has; -1 for a NULL model or an unknown kind */
ELBOW_API int elbowsim_model_count(const elbowsim_model *model, ElbowKind kind);
/* the name of thing i of a kind (valid while the model lives); NULL if out of range */
ELBOW_API const char *elbowsim_model_name(const elbowsim_model *model, ElbowKind kind, int index);
/* the index of the thing of a kind with this name; -1 if there is none */
ELBOW_API int elbowsim_model_index(const elbowsim_model *model, ElbowKind kind, const char *name);
/* the neuron driving muscle i (-1: none, or a bad argument) */
ELBOW_API int elbowsim_model_muscle_neuron(const elbowsim_model *model, int muscle);
/* the fixed step [s] and the scene's duration [s] (experiment.timestep / .duration) */
ELBOW_API double elbowsim_model_timestep(const elbowsim_model *model);
ELBOW_API double elbowsim_model_duration(const elbowsim_model *model);
/* steps in the scene's duration, round(duration / timestep), as `elbowsim run` takes */
ELBOW_API long elbowsim_model_steps(const elbowsim_model *model);
/* warnings about implausible but legal input found while loading (what `elbowsim check`
 * prints): their count, and warning i (valid while the model lives; NULL if out of range) */
ELBOW_API int elbowsim_model_warning_count(const elbowsim_model *model);
ELBOW_API const char *elbowsim_model_warning(const elbowsim_model *model, int index);

/* -------------------------------------------------------------- simulation --- */

/* builds a simulation of the model at its initial state (experiment.initial) with no
 * inputs. The model must outlive it. Returns 0 and *out, or a code with err filled. */
ELBOW_API int elbowsim_sim_create(const elbowsim_model *model, elbowsim_sim **out, ElbowErrorInfo *err);
/* destroys a simulation (NULL is a no-op) */
ELBOW_API void elbowsim_sim_destroy(elbowsim_sim *sim);
/* takes nsteps fixed steps (nsteps >= 0). Returns 0, or ELBOWSIM_ERR_SIM_FAULT when the
 * state became non-finite or exploded (see elbowsim_sim_fault; later steps return the same
 * code without stepping until a reset). The state after N steps is bit-identical to the
 * row at step N of `elbowsim run`'s timeseries.csv for the same scene. */
ELBOW_API int elbowsim_sim_step(elbowsim_sim *sim, long nsteps);
/* back to the state right after elbowsim_sim_create, inputs cleared: stepping again gives
 * bit-identical results */
ELBOW_API int elbowsim_sim_reset(elbowsim_sim *sim);
/* simulated time [s] (steps x timestep) and steps taken; NaN / -1 for NULL */
ELBOW_API double elbowsim_sim_time(const elbowsim_sim *sim);
ELBOW_API long elbowsim_sim_step_count(const elbowsim_sim *sim);
/* the fault of a faulted simulation ("" if none): when, what, the likely cause. Valid until
 * the next call on sim. */
ELBOW_API const char *elbowsim_sim_fault(const elbowsim_sim *sim);
/* why the last call on sim that returned ELBOWSIM_ERR_ARGUMENT failed ("" if none); valid
 * until the next call on sim */
ELBOW_API const char *elbowsim_sim_last_error(const elbowsim_sim *sim);

/* ------------------------------------------------------------------ inputs --- */
/* Inputs are held until changed (or reset) and act from the next step on. */

/* current [nA] injected into neuron `neuron`, added to the scene's stimuli; 0 = none.
 * Finite, |current| <= 1e4 nA (the scene's amplitude_nA range). */
ELBOW_API int elbowsim_sim_set_neuron_current(elbowsim_sim *sim, int neuron, double current_nA);

/* the value of elbowsim_sim_set_excitation that removes an override */
#define ELBOWSIM_NO_OVERRIDE (-1.0)
/* overrides muscle `muscle`'s neural input with an excitation in [0, 1]; ELBOWSIM_NO_OVERRIDE
 * gives it back to its neuron (or its constant excitation). Hill-type (hill-flv) muscles:
 * the excitation that drives their activation dynamics. Linear-Hill muscles: their neural
 * drive, i.e. the input voltage V0 + u (V_mid - V0) between the stimulus-tension curve's
 * lower limit V0 (u = 0) and its midpoint V_mid (u = 1), which reads back as activation. */
ELBOW_API int elbowsim_sim_set_excitation(elbowsim_sim *sim, int muscle, double excitation);

/* makes the scene's load `load` apply force_world [N] (world frame, at its point) instead of
 * its profile; force_world NULL gives the load back to its profile. Finite, each component
 * within +-1e5 N (the scene's range). */
ELBOW_API int elbowsim_sim_set_load(elbowsim_sim *sim, int load, const double force_world[3]);
/* the same, with the load's name (experiment.loads.<name>) */
ELBOW_API int elbowsim_sim_set_load_named(elbowsim_sim *sim, const char *name, const double force_world[3]);
/* a force of the user on a body: force_world [N] (world frame) at point_ref [m] (reference
 * frame, on the body; it moves with it). One per body, replacing the last one; force_world
 * NULL removes it. The fixed humerus takes no force: ELBOWSIM_ERR_ARGUMENT. */
ELBOW_API int elbowsim_sim_set_body_force(elbowsim_sim *sim, int body, const double point_ref[3],
                                          const double force_world[3]);
/* removes every input */
ELBOW_API int elbowsim_sim_clear_inputs(elbowsim_sim *sim);

/* ------------------------------------------------------------------- state --- */

/* the mechanism's state after the last step (or at creation) */
typedef struct ElbowState {
    double time;              /* [s] */
    long step;                /* steps taken */
    double flexion;           /* [rad] elbow flexion */
    double pronation;         /* [rad] forearm pronation */
    double flexion_rate;      /* [rad/s] */
    double pronation_rate;    /* [rad/s] */
    double forearm_elevation; /* [rad] forearm (elbow -> wrist) above the horizontal */
    double residual_eq3;      /* [m] humeroradial ball gap */
    double residual_eq4;      /* [m] humeroulnar ball gap */
    double residual_eq5;      /* [m] distal radioulnar gap */
    double residual_eq6;      /* [rad] ulna rotation about its long axis */
    double kinetic_energy;    /* [J] */
    double potential_energy;  /* [J] gravity, relative to the reference pose */
    double work;              /* [J] work done on the bodies by muscles, loads and damping */
    double energy_balance;    /* [J] kinetic + potential - work: constant (0) when the
                                 integrator conserves energy */
    int faulted;              /* 1 once the simulation faulted (elbowsim_sim_fault) */
} ElbowState;

/* copies the state into *out */
ELBOW_API int elbowsim_sim_state(const elbowsim_sim *sim, ElbowState *out);

/* Warnings: non-fatal trouble, counted per kind since creation (or reset), with the simulated
 * time of the first occurrence; the run goes on (metadata.yaml's `warnings:` holds the same). */
typedef enum {
    /* a neuron at or above its spike threshold: per neuron and step */
    ELBOWSIM_WARN_NEURON_ABOVE_THRESHOLD = 0,
    /* a fibre held at its minimum length: per muscle and step */
    ELBOWSIM_WARN_FIBER_AT_MIN = 1,
    /* a coordinate entering a limit stop: per entry */
    ELBOWSIM_WARN_STOP_IMPACT = 2,
    /* linear-Hill tension clamped (at max_tension, or at 0 while its internal tension is
     * negative): per muscle and step */
    ELBOWSIM_WARN_TENSION_CLAMPED = 3,
    /* a rigid tendon shorter than its slack length: per muscle and step */
    ELBOWSIM_WARN_TENDON_SLACK = 4,
    ELBOWSIM_WARN_COUNT = 5
} ElbowWarningKind;
/* occurrences of a kind so far; -1 on a bad argument */
ELBOW_API long elbowsim_sim_warning_count(const elbowsim_sim *sim, ElbowWarningKind kind);
/* [s] simulated time of the first occurrence (the end of its step); -1 if none yet, NaN on a
 * bad argument */
ELBOW_API double elbowsim_sim_warning_first_time(const elbowsim_sim *sim, ElbowWarningKind kind);
/* the kind's name as metadata.yaml spells it ("stop_impacts", ...); NULL out of range */
ELBOW_API const char *elbowsim_warning_name(ElbowWarningKind kind);

/* per-muscle quantities */
typedef enum {
    ELBOWSIM_TENSION = 0,              /* [N] tension along the path */
    ELBOWSIM_LENGTH = 1,               /* [m] path length */
    ELBOWSIM_SPEED = 2,                /* [m/s] dL/dt, > 0 lengthening */
    ELBOWSIM_ACTIVATION = 3,           /* 0..1 (hill-flv activation; linear-Hill neural drive) */
    ELBOWSIM_MOMENT_ARM_FLEXION = 4,   /* [m] -dL/dq about flexion, > 0 flexor */
    ELBOWSIM_MOMENT_ARM_PRONATION = 5, /* [m] -dL/dq about pronation, > 0 pronator */
    ELBOWSIM_EXCITATION = 6,           /* 0..1 hill-flv excitation (0 for linear-Hill) */
    ELBOWSIM_VOLTAGE = 7               /* [mV] the muscle's input (its neuron's membrane voltage) */
} ElbowMuscleQuantity;

/* copies one quantity of every muscle into out[0 .. n-1], n = the muscle count; capacity is
 * out's length, which must be at least n. Returns 0. */
ELBOW_API int elbowsim_sim_muscles(const elbowsim_sim *sim, ElbowMuscleQuantity quantity, double *out,
                                   int capacity);
/* one quantity of one muscle (NaN on a bad argument) */
ELBOW_API double elbowsim_sim_muscle(const elbowsim_sim *sim, ElbowMuscleQuantity quantity, int muscle);
/* membrane voltage [mV] of every neuron into out[0 .. n-1] (capacity >= the neuron count) */
ELBOW_API int elbowsim_sim_neuron_voltages(const elbowsim_sim *sim, double *out, int capacity);
/* the force [N] (world frame) load `load` applied during the last step */
ELBOW_API int elbowsim_sim_load_force(const elbowsim_sim *sim, int load, double force_world[3]);

/* --------------------------------------------- added in API version 2 --- */

/* prepares the calling thread for stepping simulations: ODE's per-thread data
 * (dAllocateODEDataForThread) and, once per process, a reference on ODE's global
 * initialisation that is never released (so creating and destroying simulations in one
 * thread never finalises ODE under another thread's step). Idempotent; 0 or
 * ELBOWSIM_ERR_INTERNAL. */
ELBOW_API int elbowsim_thread_init(void);

/* zero-copy views of a simulation's state: arrays owned by the simulation, valid (same
 * address) until elbowsim_sim_destroy, also across elbowsim_sim_reset, and refreshed at the
 * end of every call that changes the state or an input (create, step, reset, record, the
 * input setters). Read them between calls, never while another thread steps the
 * simulation. */
typedef enum {
    ELBOWSIM_VIEW_TIME = 0,        /* 1 value: simulated time [s] */
    ELBOWSIM_VIEW_Q_DEG = 1,       /* 2 values: flexion, pronation [deg] */
    ELBOWSIM_VIEW_QDOT_DEG_S = 2,  /* 2 values: flexion rate, pronation rate [deg/s] */
    ELBOWSIM_VIEW_MUSCLE = 16      /* + an ElbowMuscleQuantity: that quantity of every muscle
                                      (nmuscles values, in its unit; VOLTAGE in mV) */
} ElbowView;
/* the view `view` (ELBOWSIM_VIEW_MUSCLE + quantity for a muscle quantity) and its length in
 * *length (may be NULL); NULL (and *length 0) for a NULL sim or an unknown view */
ELBOW_API const double *elbowsim_sim_view(const elbowsim_sim *sim, int view, int *length);

/* the columns of `elbowsim run`'s timeseries.csv for this model (time_s, flexion_deg, ...,
 * load_<name>_f{x,y,z}_N, <muscle>_tension_N, ..., energy_balance_J): their count (-1 for
 * NULL) and the name of column i (valid while the model lives; NULL out of range). Units are
 * in the names. */
ELBOW_API int elbowsim_model_column_count(const elbowsim_model *model);
ELBOW_API const char *elbowsim_model_column_name(const elbowsim_model *model, int column);
/* output.record_every of the scene: `elbowsim run` writes a row every that many steps */
ELBOW_API int elbowsim_model_record_every(const elbowsim_model *model);
/* the current state as one CSV row (the values the CSV prints, unrounded) into
 * out[0 .. ncolumns-1]; capacity >= the column count */
ELBOW_API int elbowsim_sim_row(const elbowsim_sim *sim, double *out, int capacity);
/* rows elbowsim_sim_record gives for nsteps steps recording every `every` steps:
 * 1 + floor(nsteps / every) + (1 if nsteps is not a multiple of every); -1 on bad arguments */
ELBOW_API long elbowsim_record_row_count(long nsteps, int every);
/* the whole run in memory, as `elbowsim run` writes its CSV: the row of the current state,
 * then nsteps steps with a row after every step whose count is a multiple of `every` and
 * after the last one. rows holds capacity_rows rows of ncolumns doubles (row-major), at
 * least elbowsim_record_row_count(nsteps, every). *nrows (may be NULL) gets the rows
 * written. On a fault the faulty state's row is the last one and ELBOWSIM_ERR_SIM_FAULT is
 * returned (see elbowsim_sim_fault). A stepping call: see Threads above. */
ELBOW_API int elbowsim_sim_record(elbowsim_sim *sim, long nsteps, int every, double *rows, long capacity_rows,
                                  long *nrows);

/* the coordinates of the moment-arm table */
typedef enum { ELBOWSIM_COORD_FLEXION = 0, ELBOWSIM_COORD_PRONATION = 1 } ElbowCoordinate;
/* the table of `elbowsim moment-arms --coordinate C --step STEP`: the coordinate from its
 * lower to its upper limit in steps of step_deg (in (0.01, 90]), the other held at its
 * initial value; row r: angles_deg[r] [deg] and arms[r * nmuscles + i] [m] (-dL/dq, > 0
 * flexor / pronator) of muscle i. With angles_deg or arms NULL only *nrows is set (the row
 * count). Fills at most capacity_rows rows; *nrows gets the full count. 0 or a code
 * (ELBOWSIM_ERR_ARGUMENT with err filled for a bad coordinate or step). */
ELBOW_API int elbowsim_model_moment_arms(const elbowsim_model *model, ElbowCoordinate coordinate, double step_deg,
                                         double *angles_deg, double *arms, long capacity_rows, long *nrows,
                                         ElbowErrorInfo *err);

/* renders the current state offscreen (OSMesa) at width x height [px] (16..8192) from the
 * named view ("front", "side", "top", "follow"; NULL = the scene's render section, custom
 * camera included) with the scene's other render settings (background, what to draw), the
 * camera distance fitted to the arm's range of motion unless the scene sets one. Writes
 * RGB bytes, top row first, into rgb (capacity >= width * height * 3). The renderer is
 * kept for the next call with the same size and view. Returns 0, ELBOWSIM_ERR_ARGUMENT
 * (bad size or view; see elbowsim_sim_last_error) or ELBOWSIM_ERR_RENDER (no GL context,
 * or a build without the renderer). */
ELBOW_API int elbowsim_sim_render(elbowsim_sim *sim, int width, int height, const char *view, unsigned char *rgb,
                                  long capacity);

/* --------------------------------------------- added in API version 3 --- */

/* steps nsims independent simulations nsteps steps each (elbowsim_sim_step) on nthreads worker
 * threads (1..256; more threads than simulations are not started): the simulations of a sweep
 * or of many models at once. Each worker prepares itself with elbowsim_thread_init and takes
 * the next simulation not yet stepped; every simulation is stepped by one thread only, so the
 * result of each is bit for bit that of stepping it alone. The simulations may come from
 * different models; no simulation may appear twice, and none may be used by another thread
 * during the call. Returns 0 when every simulation took its steps, ELBOWSIM_ERR_SIM_FAULT when
 * one or more stopped at a fault (see elbowsim_sim_fault of each; the others still took theirs),
 * ELBOWSIM_ERR_ARGUMENT for a bad argument (nothing stepped) or ELBOWSIM_ERR_INTERNAL when a
 * thread could not be started (nothing stepped). Throughput grows with the cores that are
 * free: bench/results.md has it against the thread count. */
ELBOW_API int elbowsim_sims_step(elbowsim_sim *const *sims, int nsims, long nsteps, int nthreads);

#ifdef __cplusplus
}
#endif

#endif
