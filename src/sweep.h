/* Sweeps (app layer): a scene's `sweep:` design expanded into rows, run locally on N worker
 * processes or as a Slurm job array, resumable, with its status and its gathered table.
 *
 * A sweep folder <output.root>/<output.name>/ holds
 *   metadata.yaml   the marker (kind: sweep) and the design's description
 *   design.csv      one row per run: run, folder, then each swept key's value; written before
 *                   anything runs
 *   base.txt        what the rows share: the scene's real path and the --set values (other
 *                   than output.*); a rerun with a different design or base is refused (unless
 *                   --force), so a resumed sweep never mixes experiments
 *   <folder>/       one ordinary run folder per row (<leaf>_<value> for a one-key design whose
 *                   values are plain names, else run_00000, run_00001, ...); a failed or
 *                   interrupted attempt is <folder>.failed / <folder>.interrupted
 *   logs/           each local worker's output; slurm/ the job scripts, task lists and logs
 *   sweep.csv       the gathered table (gather.h), and its figures
 * A row is done when <folder>/metadata.yaml says complete: rerunning the sweep (or
 * resubmitting it) runs only the rows that are missing or failed. */
#ifndef ELBOW_SWEEP_H
#define ELBOW_SWEEP_H

#include <stdio.h>

#include "errors.h"
#include "model.h"
#include "run.h"
#include "sweep_folder.h"

/* the rows of a design */
typedef struct {
    const SweepDef *def;
    long nruns;
    int nkeys;
    int *index;      /* grid/zip: [nruns * nkeys] index into the key's values */
    double *sample;  /* random/lhs: [nruns * nkeys] sampled values */
    int named;       /* folders are <leaf>_<value> (one key, plain unique values) */
} SweepDesign;

/* expands the scene's design (random and lhs draw from GSL's mt19937 seeded with sw->seed:
 * the same seed gives the same rows on every machine) */
int sweep_design_build(const SweepDef *sw, SweepDesign *d, ElbowError *err);
void sweep_design_free(SweepDesign *d);
/* the YAML text of key k in row r (samples as %.17g: they parse back exactly) */
void sweep_design_value(const SweepDesign *d, long r, int k, char *out, size_t cap);
/* the run folder name of row r */
void sweep_design_folder(const SweepDesign *d, long r, char *out, size_t cap);
/* design.csv's text (header and rows) */
int sweep_design_write_csv(const SweepDesign *d, FILE *f);

/* every row of the scene's design checked as its run would load it: each listed value (and
 * each range's ends) with the scene fully loaded (meshes, masses, geometry), and every row's
 * combination through the schema and the cross-field rules. 0, or the first failure naming
 * the value's file:line:col (or the design row). Used by `check` and before a sweep runs. */
int sweep_check(const char *scene, const char *const *overrides, int noverrides, const ElbowModel *m,
                ElbowError *err);

typedef struct {
    RunOptions run;          /* scene, overrides, force (replace the sweep folder), quiet, plots, allow_large */
    int jobs;                /* local worker processes (1: in this process) */
    int slurm;               /* write a Slurm job-array script for what is left */
    int submit;              /* ... and submit it with sbatch */
    const char *slurm_opts;  /* extra sbatch options ("--partition=x --time=10"), or NULL */
    int chunk;               /* rows per array task (>= 1) */
    int max_parallel;        /* array throttle %max (0: none) */
    int gather;              /* gather the table when the local sweep ends */
} SweepOptions;

/* `elbowsim sweep` (and `elbowsim run` on a scene with a sweep): checks the design, makes or
 * resumes the sweep folder, runs what is left (or writes/submits the Slurm array), gathers */
int sweep_run(const SweepOptions *o, ElbowError *err);
/* `elbowsim run --sweep-index LIST`: rows LIST ("3", "0-9", "1,4,7-9") of the scene's design,
 * in turn in this process, each into its folder under the sweep folder (made if missing); a
 * row already complete is left as it is. A failing row does not stop the others (an output
 * error or a signal does); returns the first failure's code */
int sweep_run_index(const RunOptions *opt, const char *list, RunResult *res, ElbowError *err);
/* 1 if the scene (with overrides) holds a sweep, 0 if not, -code on a scene error */
int sweep_scene_has_sweep(const char *scene, const char *const *overrides, int noverrides, ElbowError *err);

#endif
