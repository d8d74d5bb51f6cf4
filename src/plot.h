/* PLplot figures of a run folder and of a parameter sweep (PNG, pngcairo device).
 *
 * Every figure is 1000x700 px, white background, black axes, a light grey grid, labelled
 * axes with units, a title, and a legend just right of the axes. Lines past the palette's 10
 * colours repeat them with another line style. Each is written to
 * <name>.png.tmp, checked (PNG signature and IEND trailer) and renamed into place, so a
 * failure never leaves a half-written PNG. The output is deterministic: the same CSV gives
 * the same PNG bytes. PLplot keeps global state: call these from one thread only. */
#ifndef ELBOW_PLOT_H
#define ELBOW_PLOT_H

#include "errors.h"

#define PLOT_WIDTH_PX 1000
#define PLOT_HEIGHT_PX 700
#define PLOT_MAX_POINTS 4000 /* per line; longer series are min/max decimated */
#define PLOT_MAX_FILES 8

/* the files a call made (names only, in the folder it was given), in the order written */
typedef struct {
    int n;
    char name[PLOT_MAX_FILES][32];
} PlotFiles;

/* reads <run_dir>/timeseries.csv (output.c's format) and writes, next to it:
 *   muscle_tension.png  tension [N] vs time [s], one line per muscle (paper Fig. 17/20 top)
 *   muscle_length.png   path length change from t=0 [cm] vs time, one line per muscle
 *   forearm_angle.png   forearm angle to the horizontal [deg] vs time (Fig. 18)
 *   joint_angles.png    flexion and pronation [deg] vs time
 *   residuals.png       |eq3..eq5| [m] (top panel) and |eq6| [rad] (bottom), log y, zeros
 *                       skipped
 *   joint_reactions.png joint reaction |F| and compression [N] (when those columns exist)
 *   summary.png         tension, length change and forearm angle stacked on one time axis
 *                       (laid out like the paper's Figs. 17, 18 and 20; with muscles)
 * Muscles are the columns ending in _tension_N (the prefix is the name). A figure whose
 * columns are absent is skipped. Non-finite values (a faulted run) are left as gaps.
 * Returns 0, or ELBOW_EXIT_OUTPUT with a message: missing/unreadable CSV, malformed header
 * or row ("<csv>:<line>: ..."), no data rows, unwritable folder. */
int plot_run(const char *run_dir, ElbowError *err);
/* the same, also reporting the files made (made may be NULL) */
int plot_run_files(const char *run_dir, PlotFiles *made, ElbowError *err);

/* a parameter-sweep summary from <dir>/sweep.csv: the first column is the swept value (its
 * name carries the unit, e.g. load_kg -> "load [kg]"); rows are sorted by it. Writes
 *   sweep_angle.png    every column ending in _deg vs the swept value (points + lines)
 *   sweep_tension.png  every column ending in _tension_N vs the swept value
 * each skipped when it has no columns. Errors as for plot_run. */
int plot_sweep(const char *dir, ElbowError *err);
int plot_sweep_files(const char *dir, PlotFiles *made, ElbowError *err);
/* the same figures (without point markers) from <dir>/static_opt.csv over time, named
 * static_opt_<angle|tension|activation|reactions|moment>.png (the sweep also makes
 * sweep_activation, sweep_reactions and sweep_moment when those columns are present:
 * columns ending in _activation, _force_N, _Nm) */
int plot_static_opt_files(const char *dir, PlotFiles *made, ElbowError *err);

/* a gathered sweep's response(s) against one swept value: nser series ys[i][0..n) over
 * x[0..n) (sorted by x; NaN = a run without a value, left out), points and lines */
int plot_points(const char *dir, const char *file, const char *title, const char *xlabel, const char *ylabel,
                const double *x, const double *const *ys, const char *const *labels, int nser, size_t n,
                PlotFiles *made, ElbowError *err);
/* a tornado chart: one horizontal bar per effect[i] (given largest first), labelled */
int plot_tornado(const char *dir, const char *file, const char *title, const char *xlabel,
                 const char *const *labels, const double *effect, int n, PlotFiles *made, ElbowError *err);

/* 1 if this build makes figures (ELBOW_WITH_PLOT=ON), 0 if plot.c was left out */
int plot_available(void);

/* the colour of line i (0-based) in every figure, 0..255 per channel (for tests) */
void plot_line_rgb(int i, int rgb[3]);
/* the PLplot line style (pllsty: 1 solid, 2..8 dashed/dotted) of line i: solid for the first
 * palette of colours, the next style for each repeat of the palette (for tests) */
int plot_line_style(int i);

#endif
