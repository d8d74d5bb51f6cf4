/* Run output: a folder per run under the output root, written to a temporary folder and
 * renamed into place only when the run completed. A failed or interrupted run is kept
 * for inspection under <name>.failed / <name>.interrupted, never under <name>, and its
 * metadata says so. */
#ifndef ELBOW_OUTPUT_H
#define ELBOW_OUTPUT_H

#include <stdio.h>

#include "errors.h"
#include "model.h"
#include "sim.h"

typedef struct {
    char root[ELBOW_PATH_MAX];      /* output root, e.g. "out" */
    char final_dir[ELBOW_PATH_MAX + 80];/* root/name */
    char tmp_dir[ELBOW_PATH_MAX + 160];/* root/.name.tmp-<pid> while running */
    char done_dir[ELBOW_PATH_MAX + 160];/* where it ended up (final, .failed or .interrupted) */
    FILE *csv;                      /* time series */
    char *csv_buffer;               /* stdio buffer, allocated once */
    long rows;                      /* rows written */
} RunOutput;

typedef struct {
    const char *status;   /* "complete", "failed" or "interrupted" */
    const char *message;  /* fault or interruption message ("" if none) */
    double wall_seconds;  /* wall-clock time of the step loop */
    double setup_seconds; /* scene parse + meshes + build */
    long steps;
    long frames;          /* PNG frames written */
} RunSummary;

/* creates the temporary run folder (refusing an existing final folder unless force) and
 * writes the resolved scene and the CSV header */
int output_open(RunOutput *o, const ElbowModel *m, int force, ElbowError *err);
/* one CSV row of the current state */
void output_row(RunOutput *o, const SimState *s);
/* closes the CSV, writes metadata.yaml, moves the folder into place */
int output_finish(RunOutput *o, const ElbowModel *m, const SimState *s, const RunSummary *sum,
                  int force, ElbowError *err);
/* removes the temporary folder (error before the run started) */
void output_abort(RunOutput *o);

/* mkdir -p; 0 on success */
int output_mkdir_p(const char *path);
/* writes text as a YAML double-quoted scalar (" and \\ escaped) */
void yaml_write_quoted(FILE *f, const char *text);

/* removes a folder tree (only used on run folders); 0 on success */
int output_remove_tree(const char *dir);

#endif
