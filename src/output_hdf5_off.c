/* timeseries.h5 in a build without libhdf5 (ELBOW_WITH_HDF5=OFF): scene.c refuses
 * output.format hdf5 before a run starts, so these are reached only through a bug. */
#include "output_hdf5.h"

int output_h5_open(OutputH5 **out, const char *path, const OutputColumn *cols, int ncols, ElbowError *err) {
    (void)cols;
    (void)ncols;
    *out = NULL;
    return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: this elbowsim was built without HDF5 (ELBOW_WITH_HDF5=OFF)", path);
}
int output_h5_row(OutputH5 *h, const double *values) {
    (void)h;
    (void)values;
    return -1;
}
int output_h5_check(const OutputH5 *h, ElbowError *err) {
    (void)h;
    return elbow_fail(err, ELBOW_EXIT_OUTPUT, "HDF5 output is not available in this build");
}
int output_h5_close(OutputH5 *h, ElbowError *err) {
    (void)h;
    (void)err;
    return 0;
}

int output_h5_write_tables(const char *path, const char *format, const OutputH5Table *tables, int n, ElbowError *err) {
    (void)format;
    (void)tables;
    (void)n;
    return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: this elbowsim was built without HDF5 (ELBOW_WITH_HDF5=OFF)", path);
}
int output_h5_available(void) { return 0; }
