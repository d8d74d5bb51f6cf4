/* The run report page: `elbowsim report <run-folder>` and, by default, every run write
 * <run-folder>/report.html, one self-contained page (inline CSS and script, images as files
 * inside the folder, nothing fetched from the network): the warnings, a frame scrubber with
 * play/pause when frames exist, the figures, the model report (bodies and masses, muscles,
 * moment-arm tables from the resolved scene), the metadata and the resolved scene.
 * Opened as report.html#selftest it checks itself (every image loads, the scrubber and play
 * change the frame, no script error) and writes the verdict into its #selftest element. */
#ifndef ELBOW_REPORT_H
#define ELBOW_REPORT_H

#include "errors.h"

/* writes dir/report.html (replacing an earlier one; only in a folder elbowsim made); prints
 * its path unless quiet. 0, ELBOW_EXIT_USAGE (no such folder) or ELBOW_EXIT_OUTPUT */
int report_write(const char *dir, int quiet, ElbowError *err);

#endif
