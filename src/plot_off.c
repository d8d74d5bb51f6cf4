/* plot_off: the figures of a build configured with ELBOW_WITH_PLOT=OFF (no PLplot). The
 * entry points of plot.h exist so that run.c and main.c link unchanged: a run skips its
 * figures with a warning (run.c prints plot_run's message), `elbowsim plot` fails with
 * ELBOW_EXIT_RENDER and says how to get plotting. */
#include "plot.h"

#include <string.h>

#define PLOT_OFF_MSG                                                                                         \
    "this elbowsim was built without plotting (cmake -DELBOW_WITH_PLOT=OFF): figures need "                  \
    "a build with ELBOW_WITH_PLOT=ON and PLplot (libplplot-dev, plplot-driver-cairo)"

int plot_run_files(const char *run_dir, PlotFiles *made, ElbowError *err) {
    (void)run_dir;
    if (made) memset(made, 0, sizeof *made);
    return elbow_fail(err, ELBOW_EXIT_RENDER, "%s", PLOT_OFF_MSG);
}

int plot_run(const char *run_dir, ElbowError *err) { return plot_run_files(run_dir, NULL, err); }

int plot_sweep_files(const char *dir, PlotFiles *made, ElbowError *err) {
    (void)dir;
    if (made) memset(made, 0, sizeof *made);
    return elbow_fail(err, ELBOW_EXIT_RENDER, "%s", PLOT_OFF_MSG);
}

int plot_sweep(const char *dir, ElbowError *err) { return plot_sweep_files(dir, NULL, err); }

int plot_static_opt_files(const char *dir, PlotFiles *made, ElbowError *err) { return plot_sweep_files(dir, made, err); }

int plot_available(void) { return 0; }

void plot_line_rgb(int i, int rgb[3]) {
    (void)i;
    rgb[0] = rgb[1] = rgb[2] = 0;
}

int plot_line_style(int i) {
    (void)i;
    return 1;
}

int plot_points(const char *dir, const char *file, const char *title, const char *xlabel, const char *ylabel,
                const double *x, const double *const *ys, const char *const *labels, int nser, size_t n,
                PlotFiles *made, ElbowError *err) {
    (void)dir, (void)file, (void)title, (void)xlabel, (void)ylabel, (void)x, (void)ys, (void)labels, (void)nser, (void)n;
    return plot_sweep_files(dir, made, err);
}

int plot_tornado(const char *dir, const char *file, const char *title, const char *xlabel,
                 const char *const *labels, const double *effect, int n, PlotFiles *made, ElbowError *err) {
    (void)file, (void)title, (void)xlabel, (void)labels, (void)effect, (void)n;
    return plot_sweep_files(dir, made, err);
}
