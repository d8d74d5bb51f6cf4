/* A sweep folder as it is on disk (app layer): each row's state, design.csv read back, the
 * folder's metadata, and `elbowsim sweep-status` (sweep.h describes the folder). */
#ifndef ELBOW_SWEEP_FOLDER_H
#define ELBOW_SWEEP_FOLDER_H

#include <stdio.h>
#include <stddef.h>

#include "errors.h"

/* the state of each row of a sweep folder */
typedef enum { SWEEP_ROW_MISSING = 0, SWEEP_ROW_DONE, SWEEP_ROW_FAILED, SWEEP_ROW_RUNNING } SweepRowState;
/* classifies row folder `folder` of sweep folder `dir`; why (may be NULL) gets a failed
 * row's first error line or how a dead run was recognised */
SweepRowState sweep_row_state(const char *dir, const char *folder, char *why, size_t cap);
/* `elbowsim sweep-status <folder>`: counts done, failed, running and missing, lists failed
 * rows with their first error line */
int sweep_status(const char *dir, FILE *out, ElbowError *err);

/* reads <dir>/design.csv: the swept keys' names and, per row, the folder and the values'
 * text (allocated; free with sweep_table_free) */
typedef struct {
    int nkeys;
    char **keys;     /* [nkeys] */
    long nrows;
    char **folder;   /* [nrows] */
    char **value;    /* [nrows * nkeys] */
} SweepTable;
int sweep_table_read(const char *dir, SweepTable *t, ElbowError *err);
void sweep_table_free(SweepTable *t);

/* a regular file (not a symlink, at most 64 MiB) read whole into *out (malloc'd, NUL-ended);
 * its length, or -1 with errno */
long sweep_read_file(const char *path, char **out);
/* the value of a top-level "key: value" line of a metadata.yaml text (quotes removed); 1 if found */
int sweep_meta_value(const char *text, const char *key, char *out, size_t cap);
/* 1 if dir is a marked folder of kind sweep */
int sweep_is_folder(const char *dir);
/* the temporary folder .<folder>.tmp-* of a row being (or last) written, 1 if there is one */
int sweep_find_tmp(const char *dir, const char *folder, char *tmp, size_t cap);
/* a writer on another host that wrote nothing for this long is taken for dead */
#define SWEEP_STALE_SECONDS 600
/* 1 if a temporary folder's writer is alive (same host: its pid; another host: it wrote within
 * the last SWEEP_STALE_SECONDS); 0 with why (may be NULL) saying how it was found dead */
int sweep_tmp_alive(const char *tmp, char *why, size_t cap);

#endif
