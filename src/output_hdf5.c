/* timeseries.h5 through libhdf5 (see output_hdf5.h for the layout and the guarantees). */
#include "output_hdf5.h"

#include "model.h" /* ELBOW_PATH_MAX */

#include <errno.h>
#include <hdf5.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#define CHUNK_ROWS 1024 /* rows per chunk, and per write */
#define DEFLATE_LEVEL 1 /* zlib level: the fastest; shuffle first makes doubles compress */
#define H5_FORMAT "elbowsim-timeseries 1"

typedef struct {
    hid_t dset;   /* the group's dataset */
    int first;    /* its first column in a row */
    int width;    /* its columns */
    int rank;     /* 1 (time) or 2 */
    double *buf;  /* [CHUNK_ROWS x width] rows not yet written */
} H5Group;

struct OutputH5 {
    hid_t file;
    H5Group group[OUTPUT_GROUP_COUNT];
    int ngroups;
    int buffered;      /* rows in every buf */
    hsize_t written;   /* rows in the file */
    int failed;        /* a libhdf5 call failed */
    char path[ELBOW_PATH_MAX + 200];
};

/* a string attribute: one value (n == 0) or a list of n */
static int string_attribute(hid_t where, const char *name, const char *const *values, int n) {
    hid_t type = H5Tcopy(H5T_C_S1);
    if (type < 0) return -1;
    int rc = -1;
    hid_t space = -1, attr = -1;
    if (n == 0) {
        if (H5Tset_size(type, strlen(values[0]) + 1) < 0) goto done;
        space = H5Screate(H5S_SCALAR);
    } else {
        if (H5Tset_size(type, H5T_VARIABLE) < 0) goto done;
        hsize_t dims[1] = {(hsize_t)n};
        space = H5Screate_simple(1, dims, NULL);
    }
    if (space < 0) goto done;
    attr = H5Acreate2(where, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
    if (attr < 0) goto done;
    rc = H5Awrite(attr, type, n == 0 ? (const void *)values[0] : (const void *)values) < 0 ? -1 : 0;
done:
    if (attr >= 0) H5Aclose(attr);
    if (space >= 0) H5Sclose(space);
    H5Tclose(type);
    return rc;
}

static int h5_fail(OutputH5 *h, ElbowError *err, const char *what) {
    h->failed = 1;
    return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: %s failed (libhdf5)", h->path, what);
}

static int make_dataset(OutputH5 *h, H5Group *g, const char *name, const OutputColumn *cols) {
    int rank = g->rank = g->width == 1 && cols[0].group == OUTPUT_GROUP_TIME ? 1 : 2;
    hsize_t dims[2] = {0, (hsize_t)g->width}, maxdims[2] = {H5S_UNLIMITED, (hsize_t)g->width};
    hsize_t chunk[2] = {CHUNK_ROWS, (hsize_t)g->width};
    hid_t space = H5Screate_simple(rank, dims, maxdims);
    hid_t dcpl = H5Pcreate(H5P_DATASET_CREATE);
    int ok = space >= 0 && dcpl >= 0 && H5Pset_chunk(dcpl, rank, chunk) >= 0;
    if (ok)
        ok = H5Pset_shuffle(dcpl) >= 0 && H5Pset_deflate(dcpl, DEFLATE_LEVEL) >= 0;
    if (ok) {
        g->dset = H5Dcreate2(h->file, name, H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
        ok = g->dset >= 0;
    }
    if (dcpl >= 0) H5Pclose(dcpl);
    if (space >= 0) H5Sclose(space);
    if (!ok) return -1;
    if (rank == 1) return string_attribute(g->dset, "units", &cols[0].unit, 0);
    const char **list = malloc((size_t)g->width * sizeof *list);
    if (!list) return -1;
    for (int k = 0; k < g->width; k++) list[k] = cols[k].name;
    int rc = string_attribute(g->dset, "columns", list, g->width);
    for (int k = 0; k < g->width; k++) list[k] = cols[k].unit;
    if (!rc) rc = string_attribute(g->dset, "units", list, g->width);
    free(list);
    return rc;
}

int output_h5_open(OutputH5 **out, const char *path, const OutputColumn *cols, int ncols, ElbowError *err) {
    *out = NULL;
    OutputH5 *h = calloc(1, sizeof *h);
    if (!h) return elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    snprintf(h->path, sizeof h->path, "%s", path);
    for (int k = 0; k < OUTPUT_GROUP_COUNT; k++) h->group[k].dset = -1;
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL); /* errors are reported here, with the path */
    /* O_EXCL: an existing name (even a symlink) is an error, never opened */
    h->file = H5Fcreate(path, H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT);
    if (h->file < 0) {
        int e = errno;
        free(h);
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot create: %s", path, e ? strerror(e) : "libhdf5 error");
    }
    const char *fmt = H5_FORMAT;
    if (string_attribute(h->file, "format", &fmt, 0)) {
        h5_fail(h, err, "writing the format attribute");
        output_h5_close(h, NULL);
        return err->code;
    }
    /* the groups, in column order (output_columns keeps each group's columns together) */
    for (int c = 0; c < ncols;) {
        int end = c;
        while (end < ncols && cols[end].group == cols[c].group) end++;
        H5Group *g = &h->group[h->ngroups];
        g->first = c;
        g->width = end - c;
        g->buf = malloc((size_t)CHUNK_ROWS * (size_t)g->width * sizeof *g->buf);
        h->ngroups++;
        if (!g->buf || make_dataset(h, g, output_group_names[cols[c].group], cols + c)) {
            h5_fail(h, err, "creating a dataset");
            output_h5_close(h, NULL);
            return err->code;
        }
        c = end;
    }
    *out = h;
    return 0;
}

/* writes the buffered rows of every group at the end of its dataset */
static int flush_rows(OutputH5 *h) {
    if (h->buffered == 0 || h->failed) return h->failed ? -1 : 0;
    for (int k = 0; k < h->ngroups; k++) {
        H5Group *g = &h->group[k];
        int rank = g->rank;
        hsize_t dims[2] = {h->written + (hsize_t)h->buffered, (hsize_t)g->width};
        hsize_t start[2] = {h->written, 0}, count[2] = {(hsize_t)h->buffered, (hsize_t)g->width};
        if (H5Dset_extent(g->dset, dims) < 0) return h->failed = 1, -1;
        hid_t fspace = H5Dget_space(g->dset);
        hid_t mspace = H5Screate_simple(rank, count, NULL);
        int ok = fspace >= 0 && mspace >= 0 &&
                 H5Sselect_hyperslab(fspace, H5S_SELECT_SET, start, NULL, count, NULL) >= 0 &&
                 H5Dwrite(g->dset, H5T_NATIVE_DOUBLE, mspace, fspace, H5P_DEFAULT, g->buf) >= 0;
        if (mspace >= 0) H5Sclose(mspace);
        if (fspace >= 0) H5Sclose(fspace);
        if (!ok) return h->failed = 1, -1;
    }
    h->written += (hsize_t)h->buffered;
    h->buffered = 0;
    return 0;
}

int output_h5_row(OutputH5 *h, const double *values) {
    if (h->failed) return -1;
    for (int k = 0; k < h->ngroups; k++) {
        H5Group *g = &h->group[k];
        memcpy(g->buf + (size_t)h->buffered * (size_t)g->width, values + g->first, (size_t)g->width * sizeof *values);
    }
    if (++h->buffered == CHUNK_ROWS) return flush_rows(h);
    return 0;
}

int output_h5_check(const OutputH5 *h, ElbowError *err) {
    if (!h->failed) return 0;
    return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: write failed (libhdf5%s%s)", h->path, errno ? ": " : "",
                      errno ? strerror(errno) : "");
}

int output_h5_close(OutputH5 *h, ElbowError *err) {
    if (!h) return 0;
    int bad = flush_rows(h) != 0;
    for (int k = 0; k < h->ngroups; k++) {
        if (h->group[k].dset >= 0 && H5Dclose(h->group[k].dset) < 0) bad = 1;
        free(h->group[k].buf);
    }
    errno = 0;
    if (h->file >= 0 && H5Fclose(h->file) < 0) bad = 1;
    int e = errno;
    int rc = 0;
    if ((bad || h->failed) && err)
        rc = elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: write failed: %s", h->path, e ? strerror(e) : "libhdf5 error");
    else if (bad || h->failed)
        rc = ELBOW_EXIT_OUTPUT;
    free(h);
    return rc;
}

int output_h5_available(void) { return 1; }

int output_h5_write_tables(const char *path, const char *format, const OutputH5Table *tables, int n, ElbowError *err) {
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    hid_t file = H5Fcreate(path, H5F_ACC_EXCL, H5P_DEFAULT, H5P_DEFAULT);
    if (file < 0) return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot create (libhdf5; does it exist?)", path);
    int ok = string_attribute(file, "format", &format, 0) == 0;
    for (int t = 0; t < n && ok; t++) {
        const OutputH5Table *tb = &tables[t];
        hsize_t dims[2] = {(hsize_t)tb->rows, (hsize_t)tb->cols};
        hsize_t chunk[2] = {(hsize_t)(tb->rows < 1024 ? (tb->rows > 0 ? tb->rows : 1) : 1024), (hsize_t)tb->cols};
        hid_t space = H5Screate_simple(2, dims, NULL), dcpl = H5Pcreate(H5P_DATASET_CREATE), dset = -1;
        ok = space >= 0 && dcpl >= 0 && tb->cols > 0;
        if (ok && tb->rows > 0)
            ok = H5Pset_chunk(dcpl, 2, chunk) >= 0 && H5Pset_shuffle(dcpl) >= 0 && H5Pset_deflate(dcpl, DEFLATE_LEVEL) >= 0;
        if (ok) dset = H5Dcreate2(file, tb->name, H5T_IEEE_F64LE, space, H5P_DEFAULT, dcpl, H5P_DEFAULT);
        ok = ok && dset >= 0;
        if (ok && tb->rows > 0) ok = H5Dwrite(dset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, tb->data) >= 0;
        if (ok) ok = string_attribute(dset, "columns", tb->columns, tb->cols) == 0;
        if (ok && tb->note) ok = string_attribute(dset, "description", &tb->note, 0) == 0;
        if (dset >= 0) H5Dclose(dset);
        if (dcpl >= 0) H5Pclose(dcpl);
        if (space >= 0) H5Sclose(space);
    }
    if (H5Fclose(file) < 0) ok = 0;
    if (!ok) {
        unlink(path);
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: write failed (libhdf5; disk full?)", path);
    }
    return 0;
}
