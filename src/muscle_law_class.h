/* muscle_law_class: the interface every muscle law implements (a table of function pointers,
 * like Chipmunk's cpBody klass). A law file (src/law_<name>.c) includes only this header; the
 * list of laws and the registry are in muscle_law.h. */
#ifndef ELBOW_MUSCLE_LAW_CLASS_H
#define ELBOW_MUSCLE_LAW_CLASS_H

#include <stddef.h>

#include "schema.h"

/* what the input `drive` of a law's step is */
typedef enum {
    MUSCLE_DRIVE_VOLTAGE = 0, /* the driving neuron's membrane voltage, V (SIM_PASSIVE_VOLTAGE without one) */
    MUSCLE_DRIVE_EXCITATION   /* excitation 0..1 (constant, or mapped from the neuron's voltage) */
} MuscleDrive;

/* MuscleLawOutput.flags: non-fatal conditions of a step (the simulator counts them as
 * warnings, sim.h SimWarningKind) */
enum {
    MUSCLE_LAW_FIBER_AT_MIN = 1 << 0,    /* the fibre is held at its minimum length */
    MUSCLE_LAW_TENSION_CLAMPED = 1 << 1, /* the output tension was clamped (at a maximum, or at 0
                                            while the law's internal tension is negative) */
    MUSCLE_LAW_TENDON_SLACK = 1 << 2     /* the tendon is slack: no force */
};

/* what a step reports besides the tension it returns */
typedef struct {
    double active_force; /* [N] the law's active (contractile) force */
    double activation;   /* 0..1: the law's activation (or neural drive), for output and colour */
    double fiber_length; /* [m] fibre length, 0 for laws without fibres */
    unsigned flags;      /* MUSCLE_LAW_* conditions of this step, 0 = none */
} MuscleLawOutput;

typedef struct MuscleLawClass {
    const char *name;                   /* scene value of `law:`, e.g. "linear-hill" */
    const char *section;                /* scene key of its parameter block, e.g. "linear_hill" */
    const SchemaSection *params_schema; /* its keys: offsets into its params struct */
    size_t params_size;                 /* sizeof its params struct */
    size_t state_size;                  /* sizeof its state struct (in MuscleLawState) */
    MuscleDrive drive;                  /* what `drive` means in step() */
    /* the law's documented default parameters */
    void (*defaults)(void *params);
    /* state at the start, from the initial path length [m] and excitation (0..1, laws driven by
     * excitation); returns the initial activation (0..1) */
    double (*init)(const void *params, double initial_length_m, double excitation, void *state);
    /* one step of dt [s] at path length [m] and lengthening speed [m/s] with input drive (see
     * `drive`); updates state, fills out, returns the tension along the path [N] */
    double (*step)(const void *params, void *state, double length_m, double speed_mps, double drive,
                   double dt_s, MuscleLawOutput *out);
    /* the `drive` input that gives neural drive / excitation u (0..1): what an API excitation
     * override feeds the law (excitation-driven laws: u itself) */
    double (*drive_for)(const void *state, double u);
    /* what the muscle can pull at path length [m] and lengthening speed [m/s]: the tension per
     * unit activation (active part, a = 1) and the activation-independent passive tension, both
     * along the path [N] (static optimisation: tension = a * active + passive) */
    void (*capacity)(const void *params, double length_m, double speed_mps, double *active_N, double *passive_N);
    /* the force [N] that draws a muscle at full width (render: muscle_width_by_force) */
    double (*max_force)(const void *params);
    /* optional (NULL: init's state is already the steady one, as for laws whose activation
     * starts at the initial excitation): after init, put the state into its isometric steady
     * state at path length [m] and input drive (see `drive`); `experiment.initial.settled` */
    void (*settle)(void *state, double length_m, double drive);
    /* OPTIONAL, for laws with a fibre and a tendon slack length (NULL for the others, e.g.
     * linear-hill; `elbowsim lengths` then prints the path length only): */
    /* the fibre and tendon lengths [m] at path length [m] as the law's step sees them (rigid
     * tendon), and the fibre length over the optimal fibre length */
    void (*fiber_lengths)(const void *params, double length_m, double *fiber_m, double *tendon_m, double *fiber_norm);
    /* nonzero when the scene gave tendon_slack_length: auto */
    int (*slack_is_auto)(const void *params);
    /* sets the tendon slack length so that the fibre is at its optimal length at path length [m]
     * (passive fibre, tendon at slack length: lts = L - lopt cos(alpha0)) and returns it [m];
     * negative (params unchanged) when the path is shorter than the fibre's projection */
    double (*fit_slack)(void *params, double length_m);
} MuscleLawClass;

/* drive_for of the laws driven by excitation: the excitation is the drive */
static inline double muscle_law_drive_is_excitation(const void *state, double u) {
    (void)state;
    return u;
}

#endif
