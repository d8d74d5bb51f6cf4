/* Gathering a sweep folder into one table, series and figures (see gather.h). */
#include "gather.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <gsl/gsl_multifit.h>

#include "interrupt.h"
#include "output.h"
#include "output_hdf5.h"
#include "plot.h"
#include "stree.h"
#include "model.h"
#include "sweep_folder.h"

#define GATHER_MAX_COLS 256

static const char *const state_names[] = {"missing", "done", "failed", "running"};

typedef struct {
    int n;
    char *name[GATHER_MAX_COLS];
} Columns;

static int column_index(Columns *c, const char *name, int add) {
    for (int i = 0; i < c->n; i++)
        if (!strcmp(c->name[i], name)) return i;
    if (!add || c->n >= GATHER_MAX_COLS) return -1;
    c->name[c->n] = strdup(name);
    return c->name[c->n] ? c->n++ : -1;
}

/* the summary: block of one run's metadata.yaml as (column, text) pairs into row[] */
static int read_summary(const char *path, Columns *cols, char **row, ElbowError *err) {
    ElbowError lerr = {0, ""};
    SNode *root = stree_load(path, &lerr);
    if (!root) return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s", lerr.msg);
    SNode *sum = stree_get(root, "summary");
    for (SNode *c = sum && sum->kind == SN_MAP ? sum->child : NULL; c; c = c->next) {
        if (c->kind == SN_SCALAR) {
            int i = column_index(cols, c->key, 1);
            if (i >= 0 && !row[i]) row[i] = strdup(c->text);
        } else if (c->kind == SN_MAP) { /* peak_tension_N: {muscle: value} -> muscle_peak_tension_N */
            for (SNode *e = c->child; e; e = e->next) {
                if (e->kind != SN_SCALAR) continue;
                char name[600];
                snprintf(name, sizeof name, "%s_%s", e->key, c->key);
                int i = column_index(cols, name, 1);
                if (i >= 0 && !row[i]) row[i] = strdup(e->text);
            }
        }
    }
    stree_free(root);
    return 0;
}

/* gather.h */
void csv_write_field(FILE *f, const char *s) {
    if (!strpbrk(s, ",\"\r\n")) {
        fputs(s, f);
        return;
    }
    fputc('"', f);
    for (; *s; s++) {
        if (*s == '"') fputc('"', f);
        fputc(*s, f);
    }
    fputc('"', f);
}

/* creates dir/.name.tmp-<pid> for writing; rename_into() puts it at dir/name */
static FILE *open_tmp(const char *dir, const char *name, char *tmp, size_t cap, ElbowError *err) {
    snprintf(tmp, cap, "%s/.%s.tmp-%ld", dir, name, (long)getpid());
    unlink(tmp);
    FILE *f = output_fopen_new(tmp);
    if (!f) elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot create: %s", tmp, strerror(errno));
    return f;
}

static int rename_into(FILE *f, const char *tmp, const char *dir, const char *name, ElbowError *err) {
    char final[ELBOW_PATH_MAX + 100];
    snprintf(final, sizeof final, "%s/%s", dir, name);
    if (output_fclose_checked(f, final, err)) { /* named as the file it was to become */
        unlink(tmp);
        return err->code;
    }
    if (rename(tmp, final) != 0) {
        int e = errno;
        unlink(tmp);
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "cannot rename %s to %s: %s", tmp, final, strerror(e));
    }
    return 0;
}

/* a number from a table cell, NaN if it is not one */
static double number(const char *s) {
    if (!s || !*s) return NAN;
    char *end;
    double v = strtod(s, &end);
    return (end != s && *end == '\0') ? v : NAN;
}

/* chosen columns of every done run's timeseries.csv, long format */
static int gather_series(const char *dir, const SweepTable *t, const SweepRowState *st, const GatherOptions *g,
                         ElbowError *err) {
    char want[4096];
    snprintf(want, sizeof want, "%s", g->series);
    char *names[64];
    int nw = 0;
    for (char *save = NULL, *tok = strtok_r(want, ",", &save); tok && nw < 64; tok = strtok_r(NULL, ",", &save))
        names[nw++] = tok;
    if (nw == 0) return elbow_fail(err, ELBOW_EXIT_USAGE, "--series: expected column names, got '%s'", g->series);
    char tmp[ELBOW_PATH_MAX + 100];
    FILE *out = open_tmp(dir, "sweep_series.csv", tmp, sizeof tmp, err);
    if (!out) return err->code;
    fputs("run,time_s", out);
    for (int i = 0; i < nw; i++) fprintf(out, ",%s", names[i]);
    fputc('\n', out);
    int rc = 0;
    size_t cap = 1 << 16;
    char *line = malloc(cap);
    char **cell = malloc(4096 * sizeof *cell);
    if (!line || !cell) rc = elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    int every = g->every > 0 ? g->every : 1;
    for (long r = 0; r < t->nrows && !rc; r++) {
        if (st[r] != SWEEP_ROW_DONE) continue;
        char path[ELBOW_PATH_MAX + 300];
        snprintf(path, sizeof path, "%s/%s/timeseries.csv", dir, t->folder[r]);
        FILE *f = fopen(path, "r");
        if (!f) {
            rc = elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot read: %s", path, strerror(errno));
            break;
        }
        ssize_t len;
        int idx[64], tcol = -1;
        long ln = 0;
        while ((len = getline(&line, &cap, f)) > 0 && !rc) {
            line[strcspn(line, "\r\n")] = '\0';
            int nc = 0;
            for (char *save = NULL, *tok = strtok_r(line, ",", &save); tok && nc < 4096; tok = strtok_r(NULL, ",", &save))
                cell[nc++] = tok;
            if (ln++ == 0) {
                for (int i = 0; i < nw; i++) {
                    idx[i] = -1;
                    for (int c = 0; c < nc; c++)
                        if (!strcmp(cell[c], names[i])) idx[i] = c;
                    if (idx[i] < 0)
                        rc = elbow_fail(err, ELBOW_EXIT_USAGE, "--series: %s has no column %s", path, names[i]);
                }
                for (int c = 0; c < nc; c++)
                    if (!strcmp(cell[c], "time_s")) tcol = c;
                if (tcol < 0 && !rc) rc = elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s:1: no time_s column", path);
                continue;
            }
            if ((ln - 2) % every) continue;
            fprintf(out, "%ld,%s", r, tcol < nc ? cell[tcol] : "");
            for (int i = 0; i < nw; i++) fprintf(out, ",%s", idx[i] < nc ? cell[idx[i]] : "");
            fputc('\n', out);
        }
        fclose(f);
        if (elbow_interrupted()) rc = elbow_fail(err, ELBOW_EXIT_INTERRUPTED, "interrupted by signal while gathering");
    }
    free(line);
    free(cell);
    if (rc) {
        fclose(out);
        unlink(tmp);
        return rc;
    }
    return rename_into(out, tmp, dir, "sweep_series.csv", err);
}

/* standardised regression coefficients of y on the numeric keys; 0 when computed */
static int src_coefficients(const SweepTable *t, const double *y, const int *numeric, double *beta, double *r2) {
    long n = 0;
    int p = 0;
    for (int k = 0; k < t->nkeys; k++) p += numeric[k];
    for (long r = 0; r < t->nrows; r++) n += isfinite(y[r]);
    if (p < 1 || n < p + 2) return -1;
    gsl_matrix *X = gsl_matrix_alloc((size_t)n, (size_t)p);
    gsl_vector *Y = gsl_vector_alloc((size_t)n), *c = gsl_vector_alloc((size_t)p);
    gsl_matrix *cov = gsl_matrix_alloc((size_t)p, (size_t)p);
    gsl_multifit_linear_workspace *w = gsl_multifit_linear_alloc((size_t)n, (size_t)p);
    int rc = (!X || !Y || !c || !cov || !w) ? -1 : 0;
    /* standardise each column and the response over the done rows */
    double mean[ELBOW_MAX_SWEEP_KEYS + 1] = {0}, sd[ELBOW_MAX_SWEEP_KEYS + 1] = {0};
    int col = 0;
    for (int k = 0; k <= t->nkeys && !rc; k++) {
        if (k < t->nkeys && !numeric[k]) continue;
        double s = 0, s2 = 0;
        for (long r = 0; r < t->nrows; r++) {
            if (!isfinite(y[r])) continue;
            double v = k < t->nkeys ? number(t->value[r * t->nkeys + k]) : y[r];
            s += v;
            s2 += v * v;
        }
        int slot = k < t->nkeys ? col++ : ELBOW_MAX_SWEEP_KEYS;
        mean[slot] = s / (double)n;
        sd[slot] = sqrt(fmax(0, s2 / (double)n - mean[slot] * mean[slot]));
    }
    if (!rc && !(sd[ELBOW_MAX_SWEEP_KEYS] > 0)) rc = -1; /* a constant response has no effects */
    for (int j = 0; j < p && !rc; j++)
        if (!(sd[j] > 0)) rc = -1;
    if (!rc) {
        long i = 0;
        for (long r = 0; r < t->nrows; r++) {
            if (!isfinite(y[r])) continue;
            int j = 0;
            for (int k = 0; k < t->nkeys; k++)
                if (numeric[k]) {
                    gsl_matrix_set(X, (size_t)i, (size_t)j, (number(t->value[r * t->nkeys + k]) - mean[j]) / sd[j]);
                    j++;
                }
            gsl_vector_set(Y, (size_t)i, (y[r] - mean[ELBOW_MAX_SWEEP_KEYS]) / sd[ELBOW_MAX_SWEEP_KEYS]);
            i++;
        }
        double chisq;
        if (gsl_multifit_linear(X, Y, c, cov, &chisq, w) != 0) rc = -1;
        else {
            for (int j = 0; j < p; j++) beta[j] = gsl_vector_get(c, (size_t)j);
            *r2 = 1.0 - chisq / (double)n; /* the standardised response has variance 1 */
        }
    }
    if (w) gsl_multifit_linear_free(w);
    if (cov) gsl_matrix_free(cov);
    if (c) gsl_vector_free(c);
    if (Y) gsl_vector_free(Y);
    if (X) gsl_matrix_free(X);
    return rc;
}

static const char *leaf_of(const char *key) {
    const char *l = strrchr(key, '.');
    return l ? l + 1 : key;
}

static int gather_figures(const char *dir, const SweepTable *t, const Columns *cols, char **cells,
                          const GatherOptions *g, ElbowError *err) {
    long n = t->nrows;
    int rc = 0;
    int numeric[ELBOW_MAX_SWEEP_KEYS];
    for (int k = 0; k < t->nkeys; k++) {
        numeric[k] = 1;
        for (long r = 0; r < n && numeric[k]; r++) numeric[k] = isfinite(number(t->value[r * t->nkeys + k]));
    }
    double *x = malloc(((size_t)n + 1) * sizeof *x);
    long *order = malloc(((size_t)n + 1) * sizeof *order);
    double *ybuf = malloc(((size_t)n + 1) * (size_t)(cols->n + 1) * sizeof *ybuf);
    if (!x || !order || !ybuf) rc = elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    /* the response against each numeric key: angles and peak tensions */
    static const struct {
        const char *suffix, *ylabel, *what, *file;
    } FIGS[] = {
        {"_deg", "angle [deg]", "Final angles", "angle"},
        {"_peak_tension_N", "peak tension [N]", "Peak muscle tension", "tension"},
    };
    for (int k = 0; k < t->nkeys && !rc && g->plots; k++) {
        if (!numeric[k]) continue;
        /* rows sorted by this key */
        for (long r = 0; r < n; r++) order[r] = r;
        for (long a = 1; a < n; a++) { /* insertion sort: stable, n is small for figures */
            long v = order[a], b = a - 1;
            double xv = number(t->value[v * t->nkeys + k]);
            while (b >= 0 && number(t->value[order[b] * t->nkeys + k]) > xv) {
                order[b + 1] = order[b];
                b--;
            }
            order[b + 1] = v;
        }
        for (long r = 0; r < n; r++) x[r] = number(t->value[order[r] * t->nkeys + k]);
        for (int fig = 0; fig < 2 && !rc; fig++) {
            const double *ys[64];
            const char *labels[64];
            char lab[64][128];
            int ns = 0;
            for (int c = 0; c < cols->n && ns < 64; c++) {
                const char *name = cols->name[c];
                size_t ln = strlen(name), sl = strlen(FIGS[fig].suffix);
                if (ln <= sl || strcmp(name + ln - sl, FIGS[fig].suffix)) continue;
                if (fig == 0 && strncmp(name, "final_", 6)) continue;
                double *y = ybuf + (size_t)ns * (size_t)(n + 1);
                for (long r = 0; r < n; r++) y[r] = number(cells[order[r] * cols->n + c]);
                snprintf(lab[ns], sizeof lab[ns], "%.*s", (int)(ln - sl), name);
                ys[ns] = y;
                labels[ns] = lab[ns];
                ns++;
            }
            if (!ns) continue;
            char file[200], title[400];
            if (t->nkeys == 1) snprintf(file, sizeof file, "sweep_%s.png", FIGS[fig].file);
            else snprintf(file, sizeof file, "sweep_%.60s_%s.png", leaf_of(t->keys[k]), FIGS[fig].file);
            snprintf(title, sizeof title, "%s vs %s", FIGS[fig].what, t->keys[k]);
            rc = plot_points(dir, file, title, t->keys[k], FIGS[fig].ylabel, x, ys, labels, ns, (size_t)n, NULL, err);
        }
    }
    /* the tornado chart of the response */
    const char *resp = g->response ? g->response : "final_flexion_deg";
    int rcol = -1;
    for (int c = 0; c < cols->n; c++)
        if (!strcmp(cols->name[c], resp)) rcol = c;
    if (!rc && g->response && rcol < 0)
        rc = elbow_fail(err, ELBOW_EXIT_USAGE, "--response %s: no such column in sweep.csv", g->response);
    if (!rc && rcol >= 0) {
        double *y = ybuf;
        for (long r = 0; r < n; r++) y[r] = number(cells[r * cols->n + rcol]);
        double beta[ELBOW_MAX_SWEEP_KEYS], r2 = NAN;
        if (src_coefficients(t, y, numeric, beta, &r2) == 0) {
            /* sensitivity.csv, then the chart, largest effect on top */
            char tmp[ELBOW_PATH_MAX + 100];
            FILE *f = open_tmp(dir, "sensitivity.csv", tmp, sizeof tmp, err);
            if (!f) rc = err->code;
            const char *labels[ELBOW_MAX_SWEEP_KEYS];
            double eff[ELBOW_MAX_SWEEP_KEYS];
            int ne = 0;
            if (f) {
                fprintf(f, "response,key,standardised_regression_coefficient,r_squared\n");
                for (int k = 0, j = 0; k < t->nkeys; k++) {
                    if (!numeric[k]) continue;
                    fprintf(f, "%s,%s,%.17g,%.17g\n", resp, t->keys[k], beta[j], r2);
                    labels[ne] = t->keys[k];
                    eff[ne++] = beta[j++];
                }
                rc = rename_into(f, tmp, dir, "sensitivity.csv", err);
            }
            for (int a = 1; a < ne; a++)
                for (int b = a; b > 0 && fabs(eff[b]) > fabs(eff[b - 1]); b--) {
                    double te = eff[b];
                    eff[b] = eff[b - 1];
                    eff[b - 1] = te;
                    const char *tl = labels[b];
                    labels[b] = labels[b - 1];
                    labels[b - 1] = tl;
                }
            if (!rc && g->plots) {
                char title[400];
                snprintf(title, sizeof title, "Effects on %s (R2 = %.3f)", resp, r2);
                rc = plot_tornado(dir, "sweep_tornado.png", title, "standardised regression coefficient", labels, eff, ne,
                                  NULL, err);
            }
        }
    }
    free(x);
    free(order);
    free(ybuf);
    return rc;
}

/* sweep.h5 (when this build has HDF5): /table, the numbers of sweep.csv (every key and measure
 * column; a value that is not a number is NaN), /status (0 missing, 1 done, 2 failed, 3 running)
 * and, with series, /series (sweep_series.csv's numbers); the same doubles as the CSV text */
static int gather_hdf5(const char *dir, const SweepTable *t, const Columns *cols, char **table, const SweepRowState *st,
                       int with_series, ElbowError *err) {
    long n = t->nrows;
    int nc = t->nkeys + cols->n;
    double *data = malloc(((size_t)n + 1) * (size_t)nc * sizeof *data), *status = malloc(((size_t)n + 1) * sizeof *status);
    const char **names = calloc((size_t)nc + 1, sizeof *names);
    int rc = (!data || !status || !names) ? elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory") : 0;
    for (int k = 0; !rc && k < t->nkeys; k++) names[k] = t->keys[k];
    for (int c = 0; !rc && c < cols->n; c++) names[t->nkeys + c] = cols->name[c];
    for (long r = 0; !rc && r < n; r++) {
        for (int k = 0; k < t->nkeys; k++) data[r * nc + k] = number(t->value[r * t->nkeys + k]);
        for (int c = 0; c < cols->n; c++) data[r * nc + t->nkeys + c] = number(table[r * cols->n + c]);
        status[r] = (double)st[r];
    }
    /* the series, read back from the CSV just written */
    double *ser = NULL;
    long nser = 0;
    int scols = 0;
    char **snames = NULL;
    if (!rc && with_series) {
        char path[ELBOW_PATH_MAX + 100];
        snprintf(path, sizeof path, "%s/sweep_series.csv", dir);
        FILE *f = fopen(path, "r");
        char *line = NULL;
        size_t cap = 0;
        long capn = 0;
        if (!f) rc = elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot read: %s", path, strerror(errno));
        while (!rc && getline(&line, &cap, f) > 0) {
            line[strcspn(line, "\r\n")] = '\0';
            if (!snames) {
                snames = calloc(strlen(line) + 2, sizeof *snames);
                if (!snames) break;
                for (char *sv = NULL, *tok = strtok_r(line, ",", &sv); tok; tok = strtok_r(NULL, ",", &sv))
                    snames[scols++] = strdup(tok);
                continue;
            }
            if ((nser + 1) * scols > capn) {
                capn = capn ? 2 * capn : 4096 * scols;
                double *g = realloc(ser, (size_t)capn * sizeof *g);
                if (!g) {
                    rc = elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
                    break;
                }
                ser = g;
            }
            int c = 0;
            for (char *p = line, *e; c < scols; c++) {
                ser[nser * scols + c] = *p && *p != ',' ? strtod(p, &e) : NAN;
                p = strchr(p, ',');
                if (!p) {
                    for (c++; c < scols; c++) ser[nser * scols + c] = NAN;
                    break;
                }
                p++;
                (void)e;
            }
            nser++;
        }
        free(line);
        if (f) fclose(f);
    }
    if (!rc) {
        OutputH5Table tabs[3] = {
            {"table", n, nc, data, names, "sweep.csv's key and measure columns; NaN where a row has no number"},
            {"status", n, 1, status, (const char *const[]){"status"}, "0 missing, 1 done, 2 failed, 3 running"},
            {"series", nser, scols, ser, (const char *const *)snames, "sweep_series.csv: run, time_s and the chosen columns"},
        };
        char tmp[ELBOW_PATH_MAX + 100], final[ELBOW_PATH_MAX + 100];
        snprintf(tmp, sizeof tmp, "%s/.sweep.h5.tmp-%ld", dir, (long)getpid());
        snprintf(final, sizeof final, "%s/sweep.h5", dir);
        unlink(tmp);
        rc = output_h5_write_tables(tmp, "elbowsim-sweep 1", tabs, with_series && snames ? 3 : 2, err);
        if (!rc && rename(tmp, final) != 0) {
            rc = elbow_fail(err, ELBOW_EXIT_OUTPUT, "cannot rename %s to %s: %s", tmp, final, strerror(errno));
            unlink(tmp);
        }
    }
    for (int c = 0; snames && c < scols; c++) free(snames[c]);
    free(snames);
    free(ser);
    free(data);
    free(status);
    free(names);
    return rc;
}

int gather_sweep(const char *dir, const GatherOptions *g, ElbowError *err) {
    SweepTable t;
    if (sweep_table_read(dir, &t, err)) return err->code;
    Columns cols = {0};
    SweepRowState *st = calloc((size_t)t.nrows + 1, sizeof *st);
    char **cells = calloc(((size_t)t.nrows + 1) * GATHER_MAX_COLS, sizeof *cells);
    int rc = (!st || !cells) ? elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory") : 0;
    long count[4] = {0, 0, 0, 0};
    for (long r = 0; r < t.nrows && !rc; r++) {
        st[r] = sweep_row_state(dir, t.folder[r], NULL, 0);
        count[st[r]]++;
        if (st[r] != SWEEP_ROW_DONE) continue;
        char path[ELBOW_PATH_MAX + 300];
        snprintf(path, sizeof path, "%s/%s/metadata.yaml", dir, t.folder[r]);
        rc = read_summary(path, &cols, cells + (size_t)r * GATHER_MAX_COLS, err);
        if (!rc && (r & 255) == 0 && elbow_interrupted())
            rc = elbow_fail(err, ELBOW_EXIT_INTERRUPTED, "interrupted by signal while gathering");
    }
    /* compact the cells to the columns found: row r, column c at r * ncols + c */
    int nc = cols.n;
    char **table = NULL;
    if (!rc) {
        table = calloc(((size_t)t.nrows + 1) * (size_t)(nc + 1), sizeof *table);
        if (!table) rc = elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
        for (long r = 0; table && r < t.nrows; r++)
            for (int c = 0; c < nc; c++) table[r * nc + c] = cells[(size_t)r * GATHER_MAX_COLS + c];
    }
    char tmp[ELBOW_PATH_MAX + 100];
    FILE *f = rc ? NULL : open_tmp(dir, "sweep.csv", tmp, sizeof tmp, err);
    if (!rc && !f) rc = err->code;
    if (f) {
        fputs("run,folder,status", f);
        for (int k = 0; k < t.nkeys; k++) {
            fputc(',', f);
            csv_write_field(f, t.keys[k]);
        }
        for (int c = 0; c < nc; c++) {
            fputc(',', f);
            csv_write_field(f, cols.name[c]);
        }
        fputc('\n', f);
        for (long r = 0; r < t.nrows; r++) {
            fprintf(f, "%ld,%s,%s", r, t.folder[r], state_names[st[r]]);
            for (int k = 0; k < t.nkeys; k++) {
                fputc(',', f);
                csv_write_field(f, t.value[r * t.nkeys + k]);
            }
            for (int c = 0; c < nc; c++) {
                fputc(',', f);
                if (table[r * nc + c]) csv_write_field(f, table[r * nc + c]);
            }
            fputc('\n', f);
        }
        rc = rename_into(f, tmp, dir, "sweep.csv", err);
    }
    if (!rc && g->series) rc = gather_series(dir, &t, st, g, err);
    if (!rc && output_h5_available()) rc = gather_hdf5(dir, &t, &cols, table, st, g->series != NULL, err);
    if (!rc && (g->plots || g->response)) {
        if (g->plots && !plot_available()) {
            if (!g->quiet) fprintf(stderr, "elbowsim: warning: built without plotting: the sweep has no figures\n");
            GatherOptions g2 = *g;
            g2.plots = 0;
            rc = gather_figures(dir, &t, &cols, table, &g2, err);
        } else {
            rc = gather_figures(dir, &t, &cols, table, g, err);
        }
    } else if (!rc) {
        GatherOptions g2 = *g;
        g2.plots = 0;
        rc = gather_figures(dir, &t, &cols, table, &g2, err); /* sensitivity.csv still */
    }
    if (!rc && !g->quiet)
        printf("elbowsim: gathered %s: %ld rows (%ld done, %ld failed, %ld running, %ld missing) into %s/sweep.csv\n", dir,
               t.nrows, count[SWEEP_ROW_DONE], count[SWEEP_ROW_FAILED], count[SWEEP_ROW_RUNNING],
               count[SWEEP_ROW_MISSING], dir);
    for (long i = 0; cells && i < (t.nrows + 1) * GATHER_MAX_COLS; i++) free(cells[i]);
    free(cells);
    free(table);
    free(st);
    for (int c = 0; c < cols.n; c++) free(cols.name[c]);
    sweep_table_free(&t);
    return rc;
}
