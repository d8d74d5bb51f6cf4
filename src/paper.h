/* paper: the paper's section VI experiments run in-process, each criterion compared with
 * the paper's statement (`elbowsim paper-report`, tests/test_paper.c, the README's results
 * table).
 *
 * Two geometries run the same experiments: the shipped anatomical one (the scenes folder) and
 * the paper's (its paper_geometry folder, biceps and triceps with equal 2.3 cm moment
 * arms). A criterion's range is the paper's statement turned into numbers (each entry of
 * paper_criteria says which sentence or figure); `agrees` means the measured value lies in
 * it. Nothing here is set from this model's output. */
#ifndef ELBOW_PAPER_H
#define ELBOW_PAPER_H

#include <stdio.h>

#include "errors.h"

typedef enum {
    PAPER_GEOMETRY_ANATOMICAL = 0, /* scenes/<experiment>.yaml */
    PAPER_GEOMETRY_PAPER,          /* scenes/paper_geometry/<experiment>.yaml */
    PAPER_GEOMETRY_COUNT
} PaperGeometry;

/* "anatomical", "paper" (index = PaperGeometry) */
extern const char *const paper_geometry_names[PAPER_GEOMETRY_COUNT];

typedef enum {
    PAPER_BICEPS_SHORTENING = 0, /* [cm] biceps_radius: initial length - shortest, 0..12 s */
    PAPER_TRICEPS_RATIO,         /* triceps lengthening / biceps shortening */
    PAPER_ELEVATION_AT_5S,       /* [deg] forearm above the horizontal at t = 5 s */
    PAPER_OVERSHOOT,             /* [deg] largest elevation in 0..5 s minus that at 5 s */
    PAPER_ELEVATION_END,         /* [deg] |elevation| at the end (12 s): back at 90 deg flexion */
    PAPER_TENSION_END,           /* [N] largest muscle tension at the end (12 s) */
    PAPER_PT_DOMINANT,           /* pronator teres peak tension / largest peak of the others */
    PAPER_BRD_PASSIVE,           /* [N] brachioradialis peak tension (it has no stimulus) */
    PAPER_BICEPS_TRICEPS_LENGTH, /* [mm] largest biceps or triceps length change in pronation */
    PAPER_PRONATION_RETURN,      /* [s] after the impulse ends until within 1 deg of the start */
    PAPER_NCRITERIA
} PaperCriterionId;

typedef struct {
    const char *id;      /* stable name (test messages) */
    const char *what;    /* what is measured, with its unit */
    const char *paper;   /* the paper's statement, quoted or summarised */
    const char *source;  /* section and figure */
    double lo, hi;       /* agreement range [lo, hi] in the unit of `what` */
} PaperCriterion;

/* index = PaperCriterionId */
extern const PaperCriterion paper_criteria[PAPER_NCRITERIA];

/* what one geometry's runs gave; values [unit of the criterion] */
typedef struct {
    double value[PAPER_NCRITERIA];
    int agrees[PAPER_NCRITERIA];
    /* informational (no criterion): */
    double pronation_peak_deg;        /* [deg] pronation experiment: largest pronation */
    double pronation_decay_s;         /* [s] its return: time from 50 % to 10 % of the value
                                         at 5 s, divided by ln 5 (an exponential's time constant) */
    double pronation_muscles_back_s;  /* [s] from the impulse's end until every muscle stays within
                                         1 mm of its starting length and at most 0.25 N (the paper's
                                         words are about the muscles; INFINITY = not within the run) */
    double combined_peak_flexion_deg; /* [deg] combined experiment (section VII) */
    double combined_peak_flexion_s;   /* [s] when */
    double combined_peak_pronation_deg;
    double combined_peak_pronation_s;
    double combined_flexion_stop_s;   /* [s] first contact with a flexion stop, -1 = none */
    double combined_pronation_stop_s; /* [s] first contact with a pronation stop, -1 = none */
    double combined_end_flexion_deg;  /* [deg] at the end of the run (10 s) */
    double combined_end_pronation_deg;
} PaperGeometryResult;

typedef struct {
    PaperGeometryResult geometry[PAPER_GEOMETRY_COUNT];
} PaperReport;

/* runs biceps_impulse, pronation and combined from scenes_dir and scenes_dir/paper_geometry
 * (no output written); 0 or an ELBOW_EXIT_* code with err filled */
int paper_report_run(const char *scenes_dir, PaperReport *r, ElbowError *err);
/* the report as text (markdown = 0) or as the README's results table (markdown = 1) */
void paper_report_print(FILE *f, const PaperReport *r, int markdown);

#endif
