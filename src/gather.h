/* Gathering a sweep (app layer): one table with a row per design row, from the run folders'
 * metadata, plus chosen time series and the figures (the response against each key, and a
 * tornado chart of standardised regression coefficients).
 *
 * <sweep>/sweep.csv: run, folder, status (done, failed, running, missing), each swept key's
 * value as design.csv has it, then the summary measures each run wrote in its metadata.yaml
 * (summary: final, extreme and peak values, stop contacts; nested maps become
 * <name>_<measure> columns, e.g. biceps_radius_peak_tension_N), copied as written (exact).
 * Rows of runs that are not done have empty measures. The table depends only on the run
 * folders' contents: the same design gives the same bytes whichever backend ran it.
 * <sweep>/sweep_series.csv (with series): run, time_s and the chosen timeseries.csv
 * columns of every done run, long format.
 * <sweep>/sensitivity.csv and sweep_tornado.png: standardised regression coefficients of
 * the response on the numeric keys (least squares, GSL), when there are enough done rows.
 * <sweep>/sweep.h5 (a build with HDF5): /table (sweep.csv's key and measure columns as
 * float64, `columns` attribute), /status and, with series, /series: the same doubles. */
#ifndef ELBOW_GATHER_H
#define ELBOW_GATHER_H

#include <stdio.h>

#include "errors.h"

typedef struct {
    int plots;               /* make the figures */
    int quiet;
    const char *series;      /* comma-separated timeseries.csv columns, or NULL */
    int every;               /* keep every N-th row of the series (>= 1) */
    const char *response;    /* the tornado's response column (default final_flexion_deg) */
} GatherOptions;

int gather_sweep(const char *dir, const GatherOptions *g, ElbowError *err);

/* writes s as one CSV field: as it is, or in double quotes (quotes doubled) when it holds a
 * comma, a quote or a line break (RFC 4180); the sweep's design.csv and the gathered tables */
void csv_write_field(FILE *f, const char *s);

#endif
