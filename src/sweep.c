/* Sweeps: designs, the sweep folder, local workers, Slurm job arrays, status (see sweep.h). */
#include "sweep.h"

#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <math.h>
#include <signal.h>
#include <spawn.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "gather.h"
#include "sweep_folder.h"
#include "interrupt.h"
#include "output.h"
#include "scene.h"
#include "stree.h"

extern char **environ;

/* ------------------------------------------------------------------- design --- */

static int plain_name(const char *s) {
    if (!*s) return 0;
    for (; *s; s++)
        if (!((*s >= 'a' && *s <= 'z') || (*s >= 'A' && *s <= 'Z') || (*s >= '0' && *s <= '9') || *s == '.' ||
              *s == '-' || *s == '_'))
            return 0;
    return 1;
}

static const char *key_leaf(const char *key) {
    const char *leaf = strrchr(key, '.');
    return leaf ? leaf + 1 : key;
}

int sweep_design_build(const SweepDef *sw, SweepDesign *d, ElbowError *err) {
    memset(d, 0, sizeof *d);
    d->def = sw;
    d->nkeys = sw->nkeys;
    if (sw->nkeys < 1) return elbow_fail(err, ELBOW_EXIT_SCENE, "%s: the scene has no sweep", sw->file);
    long n = 0;
    switch (sw->design) {
    case SWEEP_GRID:
        n = 1;
        for (int k = 0; k < sw->nkeys; k++) n *= sw->keys[k].nvalues;
        break;
    case SWEEP_ZIP: n = sw->keys[0].nvalues; break;
    case SWEEP_RANDOM:
    case SWEEP_LHS: n = sw->count; break;
    }
    if (n < 1 || n > ELBOW_MAX_SWEEP_RUNS)
        return elbow_fail(err, ELBOW_EXIT_SCENE, "%s:%d:%d: sweep: the design has %ld runs (1 to %d)", sw->file, sw->line,
                          sw->col, n, ELBOW_MAX_SWEEP_RUNS);
    d->nruns = n;
    size_t cells = (size_t)n * (size_t)sw->nkeys;
    if (sw->design == SWEEP_GRID || sw->design == SWEEP_ZIP) {
        d->index = malloc(cells * sizeof *d->index);
        if (!d->index) return elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
        for (long r = 0; r < n; r++) {
            long rest = r;
            for (int k = sw->nkeys - 1; k >= 0; k--) { /* the first key varies slowest */
                int nv = sw->keys[k].nvalues;
                d->index[r * sw->nkeys + k] = sw->design == SWEEP_ZIP ? (int)r : (int)(rest % nv);
                rest /= nv;
            }
        }
    } else {
        d->sample = malloc(cells * sizeof *d->sample);
        unsigned *perm = malloc((size_t)n * sizeof *perm);
        gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
        if (!d->sample || !perm || !rng) {
            free(perm);
            if (rng) gsl_rng_free(rng);
            sweep_design_free(d);
            return elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
        }
        gsl_rng_set(rng, (unsigned long)sw->seed);
        for (int k = 0; k < sw->nkeys; k++) {
            const SweepKeyDef *kd = &sw->keys[k];
            if (sw->design == SWEEP_LHS) {
                /* one sample in each of n equal strata of the range, the strata in random order */
                for (long r = 0; r < n; r++) perm[r] = (unsigned)r;
                gsl_ran_shuffle(rng, perm, (size_t)n, sizeof *perm);
            }
            for (long r = 0; r < n; r++) {
                double u = gsl_rng_uniform(rng); /* [0, 1) */
                if (sw->design == SWEEP_LHS) u = ((double)perm[r] + u) / (double)n;
                double v;
                if (kd->integer) {
                    double lo = ceil(kd->lo), hi = floor(kd->hi);
                    v = lo + floor(u * (hi - lo + 1));
                    if (v > hi) v = hi;
                } else {
                    v = kd->lo + u * (kd->hi - kd->lo);
                    if (v > kd->hi) v = kd->hi;
                }
                d->sample[r * sw->nkeys + k] = v;
            }
        }
        free(perm);
        gsl_rng_free(rng);
    }
    /* folder names: <leaf>_<value> when that names every row uniquely, else run_NNNNN */
    d->named = sw->nkeys == 1 && d->index != NULL;
    for (long r = 0; r < n && d->named; r++) {
        const char *v = sw->keys[0].values[d->index[r]];
        if (!plain_name(v) || strlen(v) > 60) d->named = 0;
        for (long q = 0; q < r && d->named; q++)
            if (!strcmp(sw->keys[0].values[d->index[q]], v)) d->named = 0;
    }
    return 0;
}

void sweep_design_free(SweepDesign *d) {
    free(d->index);
    free(d->sample);
    d->index = NULL;
    d->sample = NULL;
}

void sweep_design_value(const SweepDesign *d, long r, int k, char *out, size_t cap) {
    if (d->index) snprintf(out, cap, "%s", d->def->keys[k].values[d->index[r * d->nkeys + k]]);
    else if (d->def->keys[k].integer) snprintf(out, cap, "%.0f", d->sample[r * d->nkeys + k]);
    else snprintf(out, cap, "%.17g", d->sample[r * d->nkeys + k]);
}

void sweep_design_folder(const SweepDesign *d, long r, char *out, size_t cap) {
    if (d->named) snprintf(out, cap, "%.60s_%.60s", key_leaf(d->def->keys[0].key), d->def->keys[0].values[d->index[r]]);
    else snprintf(out, cap, "run_%05ld", r);
}


int sweep_design_write_csv(const SweepDesign *d, FILE *f) {
    fputs("run,folder", f);
    for (int k = 0; k < d->nkeys; k++) {
        fputc(',', f);
        csv_write_field(f, d->def->keys[k].key);
    }
    fputc('\n', f);
    char v[ELBOW_SWEEP_VALUE_MAX + 8], folder[160];
    for (long r = 0; r < d->nruns; r++) {
        sweep_design_folder(d, r, folder, sizeof folder);
        fprintf(f, "%ld,%s", r, folder);
        for (int k = 0; k < d->nkeys; k++) {
            sweep_design_value(d, r, k, v, sizeof v);
            fputc(',', f);
            csv_write_field(f, v);
        }
        fputc('\n', f);
    }
    return ferror(f) ? -1 : 0;
}

/* design.csv's text in memory (malloc'd) */
static char *design_text(const SweepDesign *d, size_t *len) {
    char *text = NULL;
    FILE *f = open_memstream(&text, len);
    if (!f) return NULL;
    int bad = sweep_design_write_csv(d, f);
    if (fclose(f) != 0 || bad) {
        free(text);
        return NULL;
    }
    return text;
}

/* ------------------------------------------------------------- overrides --- */

/* a YAML double-quoted scalar of s (for --set output.root=...) */
static void yaml_quoted_into(char *out, size_t cap, const char *s) {
    size_t q = 0;
    if (cap < 3) return;
    out[q++] = '"';
    for (; *s && q + 3 < cap; s++) {
        if (*s == '"' || *s == '\\') out[q++] = '\\';
        out[q++] = *s;
    }
    out[q++] = '"';
    out[q] = '\0';
}

/* the overrides of row r: the user's, then sweep=null, key=value for each key, and the
 * folder (output.root = the sweep folder, output.name = the row's folder). Strings in buf. */
typedef struct {
    const char **ov;
    int n;
    char *buf;
} RowOverrides;

static int row_overrides(const SweepDesign *d, long r, const char *const *user, int nuser, const char *sweep_dir,
                         RowOverrides *ro, ElbowError *err) {
    size_t cap = (size_t)(d->nkeys + 2) * (ELBOW_SWEEP_VALUE_MAX + 300) + 2 * ELBOW_PATH_MAX + 400;
    ro->ov = calloc((size_t)nuser + (size_t)d->nkeys + 4, sizeof *ro->ov);
    ro->buf = malloc(cap);
    ro->n = 0;
    if (!ro->ov || !ro->buf) {
        free(ro->ov);
        free(ro->buf);
        return elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    }
    for (int i = 0; i < nuser; i++) ro->ov[ro->n++] = user[i];
    ro->ov[ro->n++] = "sweep=null";
    size_t at = 0;
    char v[ELBOW_SWEEP_VALUE_MAX + 8];
    for (int k = 0; k < d->nkeys; k++) {
        sweep_design_value(d, r, k, v, sizeof v);
        ro->ov[ro->n++] = ro->buf + at;
        at += (size_t)snprintf(ro->buf + at, cap - at, "%s=%s", d->def->keys[k].key, v) + 1;
    }
    if (sweep_dir) {
        char quoted[2 * ELBOW_PATH_MAX + 8], folder[160];
        yaml_quoted_into(quoted, sizeof quoted, sweep_dir);
        ro->ov[ro->n++] = ro->buf + at;
        at += (size_t)snprintf(ro->buf + at, cap - at, "output.root=%s", quoted) + 1;
        sweep_design_folder(d, r, folder, sizeof folder);
        ro->ov[ro->n++] = ro->buf + at;
        at += (size_t)snprintf(ro->buf + at, cap - at, "output.name=%s", folder) + 1;
    }
    return 0;
}

static void row_overrides_free(RowOverrides *ro) {
    free(ro->ov);
    free(ro->buf);
}

/* "a = 1, b = 2" for messages */
static void row_text(const SweepDesign *d, long r, char *out, size_t cap) {
    size_t at = 0;
    out[0] = '\0';
    char v[ELBOW_SWEEP_VALUE_MAX + 8];
    for (int k = 0; k < d->nkeys && at + 1 < cap; k++) {
        sweep_design_value(d, r, k, v, sizeof v);
        at += (size_t)snprintf(out + at, cap - at, "%s%s = %s", k ? ", " : "", d->def->keys[k].key, v);
    }
}

/* ------------------------------------------------------------------ check --- */

int sweep_scene_has_sweep(const char *scene, const char *const *overrides, int noverrides, ElbowError *err) {
    ElbowModel *m = calloc(1, sizeof *m);
    if (!m) return -elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    model_init(m);
    int rc = scene_load(scene, overrides, noverrides, m, err);
    int has = m->sweep.nkeys > 0;
    model_free(m);
    free(m);
    return rc ? -rc : has;
}

/* the scene with the user's overrides and key=value for one key of the design (the others
 * at the scene's own values), fully loaded as `check` loads a scene */
static int check_one(const char *scene, const char *const *user, int nuser, const char *assignment, ElbowModel *vm,
                     ElbowError *err) {
    const char **ov = calloc((size_t)nuser + 2, sizeof *ov);
    if (!ov) return elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    for (int i = 0; i < nuser; i++) ov[i] = user[i];
    ov[nuser] = "sweep=null";
    ov[nuser + 1] = assignment;
    int rc = run_load_model(scene, ov, nuser + 2, vm, err);
    model_free(vm);
    free(ov);
    return rc;
}

int sweep_check(const char *scene, const char *const *overrides, int noverrides, const ElbowModel *m,
                ElbowError *err) {
    const SweepDef *sw = &m->sweep;
    if (sw->nkeys == 0) return 0;
    SweepDesign d;
    if (sweep_design_build(sw, &d, err)) return err->code;
    ElbowModel *vm = calloc(1, sizeof *vm);
    int rc = vm ? 0 : elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    /* 1. every listed value, and every range's ends, with the scene fully loaded */
    for (int k = 0; k < sw->nkeys && !rc; k++) {
        const SweepKeyDef *kd = &sw->keys[k];
        char label[400];
        if (sw->short_form) snprintf(label, sizeof label, "sweep.values");
        else snprintf(label, sizeof label, "sweep.keys.%.300s", kd->key);
        int nv = kd->has_range ? 2 : kd->nvalues;
        for (int v = 0; v < nv && !rc; v++) {
            char text[ELBOW_SWEEP_VALUE_MAX + 8], assignment[ELBOW_SWEEP_VALUE_MAX + 300];
            if (kd->has_range) {
                double x = v == 0 ? kd->lo : kd->hi;
                if (kd->integer) x = v == 0 ? ceil(kd->lo) : floor(kd->hi);
                snprintf(text, sizeof text, kd->integer ? "%.0f" : "%.17g", x);
            } else {
                snprintf(text, sizeof text, "%s", kd->values[v]);
            }
            snprintf(assignment, sizeof assignment, "%s=%s", kd->key, text);
            ElbowError verr = {0, ""};
            if (check_one(scene, overrides, noverrides, assignment, vm, &verr)) {
                if (kd->has_range)
                    rc = elbow_fail(err, verr.code, "%.1000s:%d:%d: %s.range: with %s = %s (the range's %s end): %.900s",
                                    kd->values_file, kd->line, kd->col, label, kd->key, text, v ? "upper" : "lower", verr.msg);
                else
                    rc = elbow_fail(err, verr.code, "%.1000s:%d:%d: %s[%d]: with %s = %s: %.900s", kd->values_file,
                                    kd->value_line[v], kd->value_col[v], label, v, kd->key, text, verr.msg);
            }
        }
    }
    /* 2. every row's combination through the schema and the cross-field rules (the tree is
     * parsed once and copied per row; meshes were loaded in 1.) */
    if (!rc && sw->nkeys > 1) {
        SNode *base = stree_load(scene, err);
        if (!base) rc = err->code ? err->code : ELBOW_EXIT_SCENE;
        for (int i = 0; i < noverrides && !rc; i++)
            if (stree_set(base, overrides[i], err)) rc = err->code;
        if (!rc && stree_set(base, "sweep=null", err)) rc = err->code;
        for (long r = 0; r < d.nruns && !rc; r++) {
            RowOverrides ro;
            if (row_overrides(&d, r, NULL, 0, NULL, &ro, err)) {
                rc = err->code;
                break;
            }
            ElbowError verr = {0, ""};
            SNode *t = stree_copy(base, &verr);
            int vrc = t ? 0 : (verr.code ? verr.code : ELBOW_EXIT_INTERNAL);
            for (int i = 1; i < ro.n && !vrc; i++) vrc = stree_set(t, ro.ov[i], &verr); /* [0] is sweep=null */
            if (!vrc) {
                model_init(vm);
                vrc = scene_from_tree(t, scene, vm, &verr);
                model_free(vm);
            }
            stree_free(t);
            row_overrides_free(&ro);
            if (vrc) {
                char rt[1200];
                row_text(&d, r, rt, sizeof rt);
                rc = elbow_fail(err, vrc, "%.1000s:%d:%d: sweep: design row %ld (design.csv line %ld): with %.1200s: %.900s",
                                sw->file, sw->line, sw->col, r, r + 2, rt, verr.msg);
            }
        }
        stree_free(base);
    }
    free(vm);
    sweep_design_free(&d);
    return rc;
}

/* ------------------------------------------------------------ the folder --- */

/* the sweep folder's metadata body: the design, for people and for sweep-status */
static char *sweep_meta_body(const SweepDesign *d, const char *scene) {
    char *body = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&body, &len);
    if (!f) return NULL;
    fputs("scene: ", f);
    yaml_write_quoted(f, scene);
    fprintf(f, "\ndesign: %s\nruns: %ld\nkeys:\n", sweep_design_names[d->def->design], d->nruns);
    for (int k = 0; k < d->nkeys; k++) {
        fputs("  - ", f);
        yaml_write_quoted(f, d->def->keys[k].key);
        fputc('\n', f);
    }
    if (d->sample) fprintf(f, "count: %d\nseed: %d\n", d->def->count, d->def->seed);
    fputs("files:\n  design: design.csv\n  table: sweep.csv\n", f);
    if (fclose(f) != 0) {
        free(body);
        return NULL;
    }
    return body;
}

/* what the rows share besides the design: the scene (its real path) and the --set overrides
 * other than output.* (base.txt); a resumed sweep must have the same, or its rows would be
 * runs of different experiments */
static char *base_text(const char *scene, const char *const *overrides, int noverrides, size_t *len) {
    char *text = NULL;
    FILE *f = open_memstream(&text, len);
    if (!f) return NULL;
    char real[PATH_MAX];
    fprintf(f, "scene: %s\n", realpath(scene, real) ? real : scene);
    for (int i = 0; i < noverrides; i++)
        if (strncmp(overrides[i], "output.", 7)) fprintf(f, "set: %s\n", overrides[i]);
    if (fclose(f) != 0) {
        free(text);
        return NULL;
    }
    return text;
}

/* 1 if dir/name holds exactly text[0..len) */
static int file_is(const char *dir, const char *name, const char *text, size_t len) {
    char path[ELBOW_PATH_MAX + 40], *old = NULL;
    snprintf(path, sizeof path, "%s/%s", dir, name);
    long n = sweep_read_file(path, &old);
    int same = n == (long)len && !memcmp(old, text, len);
    free(old);
    return same;
}

static int write_new(const char *dir, const char *name, const char *text, size_t len, ElbowError *err) {
    char path[ELBOW_PATH_MAX + 200];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = output_fopen_new(path);
    if (!f) return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot create: %s", path, strerror(errno));
    fwrite(text, 1, len, f);
    return output_fclose_checked(f, path, err);
}

/* makes <root>/<name>/ with design.csv and base.txt (atomically: a temporary folder, renamed),
 * or checks an existing one holds this design and base; --force replaces a sweep folder of
 * another design */
static int sweep_folder_prepare(const ElbowModel *m, const SweepDesign *d, const RunOptions *opt, int force, char *dir,
                                size_t cap, ElbowError *err) {
    size_t len = 0, blen = 0;
    const char *scene = opt->scene_path;
    char *text = design_text(d, &len);
    char *base = base_text(scene, opt->overrides, opt->noverrides, &blen);
    char *body = sweep_meta_body(d, scene);
    if (!text || !body || !base) {
        free(text);
        free(body);
        free(base);
        return elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    }
    snprintf(dir, cap, "%s/%s", m->output.root, m->output.name);
    int rc = 0;
    struct stat st;
    if (lstat(dir, &st) == 0 && sweep_is_folder(dir)) {
        int same = file_is(dir, "design.csv", text, len), same_base = file_is(dir, "base.txt", base, blen);
        if (same && same_base && !force) goto done; /* resume */
        if (!force) {
            rc = elbow_fail(err, ELBOW_EXIT_OUTPUT,
                            "%s holds a sweep of %s: pass --force to replace it, or --set output.name=<other>", dir,
                            !same ? "another design (its design.csv differs)"
                                  : "the same design but another scene or other --set values (its base.txt differs: "
                                    "resuming would mix different experiments)");
            goto done;
        }
    }
    RunFolder fold;
    if (output_folder_open(&fold, m->output.root, m->output.name, "sweep", force, err)) {
        rc = err->code;
        goto done;
    }
    if (write_new(fold.tmp_dir, "design.csv", text, len, err) || write_new(fold.tmp_dir, "base.txt", base, blen, err) ||
        output_write_metadata(fold.tmp_dir, "sweep", RUN_RUNNING, body, err)) {
        rc = err->code;
        output_folder_abort(&fold);
        goto done;
    }
    if (output_folder_place(&fold, RUN_COMPLETE, force, err)) {
        /* another task of the same sweep may have made it first: fine if it holds this design */
        int same = sweep_is_folder(dir) && file_is(dir, "design.csv", text, len) && file_is(dir, "base.txt", base, blen);
        output_folder_abort(&fold);
        if (same) err->code = 0, err->msg[0] = '\0';
        else rc = err->code;
        goto done;
    }
    /* placed as "complete" (the rename's rule); the sweep is running until it ends */
    if (output_write_metadata(dir, "sweep", RUN_RUNNING, body, err)) rc = err->code;
done:
    free(text);
    free(body);
    free(base);
    return rc;
}

static int set_sweep_status(const char *dir, const SweepDesign *d, const char *scene, RunStatus status,
                            ElbowError *err) {
    char *body = sweep_meta_body(d, scene);
    if (!body) return elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    int rc = output_write_metadata(dir, "sweep", status, body, err);
    free(body);
    return rc;
}

/* removes what an earlier attempt at a row left (marked folders only), before it reruns */
static void clear_attempts(const char *dir, const char *folder) {
    static const char *const ends[] = {"failed", "interrupted"};
    char path[ELBOW_PATH_MAX + 240];
    for (int i = 0; i < 2; i++) {
        snprintf(path, sizeof path, "%s/%s.%s", dir, folder, ends[i]);
        if (output_is_run_folder(path, NULL, 0)) output_remove_tree(path);
    }
    char tmp[ELBOW_PATH_MAX + 240];
    while (sweep_find_tmp(dir, folder, tmp, sizeof tmp) && !sweep_tmp_alive(tmp, NULL, 0) && output_is_run_folder(tmp, NULL, 0))
        if (output_remove_tree(tmp)) break;
}

/* ------------------------------------------------------------- one row --- */

/* loads the scene's design (the model keeps the sweep; the caller frees both) */
static int load_design(const RunOptions *opt, ElbowModel *m, SweepDesign *d, ElbowError *err) {
    model_init(m);
    if (scene_load(opt->scene_path, opt->overrides, opt->noverrides, m, err)) return err->code;
    if (m->sweep.nkeys == 0)
        return elbow_fail(err, ELBOW_EXIT_USAGE, "%s has no sweep: block (--sweep-index runs one row of a sweep)",
                          opt->scene_path);
    return sweep_design_build(&m->sweep, d, err);
}

/* row r into sweep folder dir (which holds the design); a complete row is left alone */
static int run_row(const RunOptions *opt, const SweepDesign *d, const char *dir, long r, const char *label,
                   RunResult *res, int *skipped, ElbowError *err) {
    memset(res, 0, sizeof *res);
    char folder[160];
    sweep_design_folder(d, r, folder, sizeof folder);
    *skipped = 0;
    SweepRowState st = sweep_row_state(dir, folder, NULL, 0);
    if (st == SWEEP_ROW_DONE) {
        *skipped = 1;
        return 0;
    }
    if (st == SWEEP_ROW_RUNNING)
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s/%s: this row is being run by another process", dir, folder);
    clear_attempts(dir, folder);
    RowOverrides ro;
    if (row_overrides(d, r, opt->overrides, opt->noverrides, dir, &ro, err)) return err->code;
    RunOptions sub = *opt;
    sub.overrides = ro.ov;
    sub.noverrides = ro.n;
    sub.force = 0;
    sub.quiet = 1; /* the sweep reports each row; its progress carries the label */
    sub.progress_label = opt->quiet ? NULL : label;
    sub.defer_warnings = 1;
    sub.write_output = 1;
    int rc = run_scene(&sub, res, err);
    row_overrides_free(&ro);
    if (res->video_warning[0] && !opt->quiet)
        fprintf(stderr, "elbowsim: warning: no video: %s\n", res->video_warning);
    return rc;
}

/* parses "3", "0-9" and comma lists of them into rows (malloc'd); the count, or -1 */
static long parse_rows(const char *list, long nruns, long **rows, char *bad, size_t cap) {
    long n = 0, capn = 16;
    *rows = malloc((size_t)capn * sizeof **rows);
    const char *p = list;
    while (*rows && *p) {
        char *end;
        errno = 0;
        long a = strtol(p, &end, 10), b = a;
        if (end == p || errno || a < 0) break;
        p = end;
        if (*p == '-') {
            b = strtol(++p, &end, 10);
            if (end == p || errno || b < a) break;
            p = end;
        }
        if (b >= nruns) {
            snprintf(bad, cap, "row %ld is past the design (rows 0 to %ld)", b, nruns - 1);
            free(*rows);
            *rows = NULL;
            return -1;
        }
        for (long r = a; r <= b; r++) {
            if (n == capn) {
                long *grown = realloc(*rows, (size_t)(capn *= 2) * sizeof **rows);
                if (!grown) {
                    free(*rows);
                    *rows = NULL;
                    return -1;
                }
                *rows = grown;
            }
            (*rows)[n++] = r;
        }
        if (*p == ',') p++;
        else if (*p) break;
    }
    if (!*rows || *p || n == 0) {
        if (*rows) snprintf(bad, cap, "expected row numbers such as 3, 0-9 or 1,4,7-9, got '%.100s'", list);
        free(*rows);
        *rows = NULL;
        return -1;
    }
    return n;
}

int sweep_run_index(const RunOptions *opt, const char *list, RunResult *res, ElbowError *err) {
    memset(res, 0, sizeof *res);
    ElbowModel *m = calloc(1, sizeof *m);
    if (!m) return elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    SweepDesign d;
    memset(&d, 0, sizeof d);
    long *rows = NULL, nrows = 0;
    int rc = load_design(opt, m, &d, err);
    char dir[2 * ELBOW_PATH_MAX + 8], bad[200] = "out of memory";
    if (!rc && (nrows = parse_rows(list, d.nruns, &rows, bad, sizeof bad)) < 0)
        rc = elbow_fail(err, ELBOW_EXIT_USAGE, "--sweep-index %.100s: %s (the design of %s)", list, bad, opt->scene_path);
    if (!rc) rc = sweep_folder_prepare(m, &d, opt, 0, dir, sizeof dir, err);
    /* the rows in turn, in this process (one start-up for all of them); a failing row does
     * not stop the others, an output error or a signal does */
    int first_rc = rc;
    for (long i = 0; !rc && i < nrows; i++) {
        int skipped = 0;
        ElbowError rerr = {0, ""};
        RunResult r;
        int rrc = run_row(opt, &d, dir, rows[i], NULL, &r, &skipped, &rerr);
        if (!rrc && skipped && !opt->quiet) printf("elbowsim: row %ld of %s is complete already\n", rows[i], dir);
        if (rrc) {
            if (!first_rc) {
                first_rc = rrc;
                *err = rerr;
            }
            if (nrows > 1) fprintf(stderr, "elbowsim: row %ld failed: %s\n", rows[i], rerr.msg);
            if (rrc == ELBOW_EXIT_INTERRUPTED || rrc == ELBOW_EXIT_OUTPUT) break;
        }
        if (run_interrupted()) {
            if (!first_rc) first_rc = elbow_fail(err, ELBOW_EXIT_INTERRUPTED, "interrupted by signal after row %ld", rows[i]);
            break;
        }
    }
    free(rows);
    sweep_design_free(&d);
    model_free(m);
    free(m);
    return first_rc;
}

/* -------------------------------------------------------- local workers --- */

/* the path of this elbowsim binary (the workers and Slurm tasks run the same one) */
static int self_exe(char *out, size_t cap) {
    ssize_t n = readlink("/proc/self/exe", out, cap - 1);
    if (n <= 0) return -1;
    out[n] = '\0';
    return 0;
}

static int spawn_rows(const char *exe, const SweepOptions *o, const long *rows, long n, const char *log, pid_t *pid) {
    int nargs = 10 + 2 * o->run.noverrides;
    const char **argv = calloc((size_t)nargs, sizeof *argv);
    char *idx = malloc((size_t)n * 12 + 1);
    if (!argv || !idx) {
        free(argv);
        free(idx);
        return ENOMEM;
    }
    size_t at = 0;
    for (long i = 0; i < n; i++) at += (size_t)sprintf(idx + at, "%s%ld", i ? "," : "", rows[i]);
    int a = 0;
    argv[a++] = exe;
    argv[a++] = "run";
    argv[a++] = o->run.scene_path;
    for (int i = 0; i < o->run.noverrides; i++) {
        argv[a++] = "--set";
        argv[a++] = o->run.overrides[i];
    }
    argv[a++] = "--sweep-index";
    argv[a++] = idx;
    argv[a++] = "--quiet";
    if (!o->run.plots) argv[a++] = "--no-plots";
    if (o->run.allow_large) argv[a++] = "--allow-large";
    argv[a] = NULL;
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addopen(&fa, STDOUT_FILENO, log, O_WRONLY | O_CREAT | O_TRUNC | O_NOFOLLOW | O_CLOEXEC, 0666);
    posix_spawn_file_actions_adddup2(&fa, STDOUT_FILENO, STDERR_FILENO);
    int e = posix_spawn(pid, exe, &fa, NULL, (char *const *)argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    free(argv);
    free(idx);
    return e;
}

/* runs rows todo[0..ntodo) on o->jobs worker processes (or here, for 1 job); counts */
static int run_local(const SweepOptions *o, const SweepDesign *d, const char *dir, const long *todo, long ntodo,
                     long *ndone, long *nfailed, ElbowError *err) {
    *ndone = *nfailed = 0;
    int first_rc = 0;
    char folder[160], why[1200];
    if (o->jobs <= 1) {
        for (long i = 0; i < ntodo && !run_interrupted(); i++) {
            RunResult res;
            int skipped;
            ElbowError rerr = {0, ""};
            sweep_design_folder(d, todo[i], folder, sizeof folder);
            char label[64], rt[1200];
            snprintf(label, sizeof label, "run %ld of %ld", i + 1, ntodo);
            if (!o->run.quiet) {
                row_text(d, todo[i], rt, sizeof rt);
                printf("elbowsim: sweep %s: %s (%s)\n", label, rt, folder);
                fflush(stdout);
            }
            int rc = run_row(&o->run, d, dir, todo[i], label, &res, &skipped, &rerr);
            if (rc == ELBOW_EXIT_INTERRUPTED) break;
            if (rc) {
                (*nfailed)++;
                if (!first_rc) first_rc = rc;
                fprintf(stderr, "elbowsim: sweep: row %ld (%s) failed: %s\n", todo[i], folder, rerr.msg);
                if (rc == ELBOW_EXIT_OUTPUT) { /* a full disk or an unwritable folder: the next rows would fail too */
                    fprintf(stderr, "elbowsim: sweep: stopping at the output error (rerun to resume)\n");
                    break;
                }
            } else {
                (*ndone)++;
            }

        }
        return first_rc;
    }
    char exe[PATH_MAX], logs[2 * ELBOW_PATH_MAX + 80];
    if (self_exe(exe, sizeof exe)) return elbow_fail(err, ELBOW_EXIT_INTERNAL, "cannot find this program (/proc/self/exe)");
    snprintf(logs, sizeof logs, "%s/logs", dir);
    if (mkdir(logs, 0777) != 0 && errno != EEXIST)
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot create: %s", logs, strerror(errno));
    /* each worker process runs a chunk of rows (one start-up per chunk): small enough that
     * the workers finish together, large enough that start-up is shared */
    long chunk = ntodo / ((long)o->jobs * 4);
    chunk = chunk < 1 ? 1 : chunk > 100 ? 100 : chunk;
    pid_t *pids = calloc((size_t)o->jobs, sizeof *pids);
    long *first = calloc((size_t)o->jobs, sizeof *first), *count = calloc((size_t)o->jobs, sizeof *count);
    if (!pids || !first || !count) {
        free(pids);
        free(first);
        free(count);
        return elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    }
    long next = 0, finished = 0;
    int running = 0, stop = 0;
    while (running > 0 || (next < ntodo && !stop)) {
        while (!stop && running < o->jobs && next < ntodo) {
            int slot = 0;
            while (pids[slot]) slot++;
            char log[2 * ELBOW_PATH_MAX + 300];
            long n = ntodo - next < chunk ? ntodo - next : chunk;
            sweep_design_folder(d, todo[next], folder, sizeof folder);
            snprintf(log, sizeof log, "%s/%s.log", logs, folder);
            int e = spawn_rows(exe, o, todo + next, n, log, &pids[slot]);
            if (e) {
                pids[slot] = 0;
                if (!first_rc) first_rc = elbow_fail(err, ELBOW_EXIT_INTERNAL, "cannot start a worker: %s", strerror(e));
                stop = 1;
                break;
            }
            first[slot] = next;
            count[slot] = n;
            next += n;
            running++;
        }
        if (running == 0) break;
        int status;
        pid_t p = waitpid(-1, &status, 0);
        if (p < 0) {
            if (errno == EINTR) {
                if (run_interrupted() && !stop) {
                    stop = 1;
                    for (int s = 0; s < o->jobs; s++)
                        if (pids[s]) kill(pids[s], SIGTERM); /* they keep their folders as .interrupted */
                }
                continue;
            }
            break;
        }
        int slot = 0;
        while (slot < o->jobs && pids[slot] != p) slot++;
        if (slot == o->jobs) continue;
        pids[slot] = 0;
        running--;
        int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
        if (code == ELBOW_EXIT_INTERRUPTED || run_interrupted()) stop = 1;
        /* what each row of the chunk came to */
        for (long i = first[slot]; i < first[slot] + count[slot]; i++) {
            sweep_design_folder(d, todo[i], folder, sizeof folder);
            SweepRowState st = sweep_row_state(dir, folder, why, sizeof why);
            finished++;
            if (st == SWEEP_ROW_DONE) {
                (*ndone)++;
            } else if (!stop || st == SWEEP_ROW_FAILED) {
                if (st != SWEEP_ROW_FAILED && stop) continue;
                (*nfailed)++;
                if (!first_rc) first_rc = code ? code : ELBOW_EXIT_SIM_FAULT;
                fprintf(stderr, "elbowsim: sweep: row %ld (%s) failed: %s\n", todo[i], folder,
                        why[0] ? why : "see its log in logs/");
            }
            if (!o->run.quiet && (st == SWEEP_ROW_DONE || !stop)) {
                printf("elbowsim: sweep: run %ld of %ld (%s) %s\n", finished, ntodo, folder,
                       st == SWEEP_ROW_DONE ? "done" : "failed");
                fflush(stdout);
            }
        }
        if (code == ELBOW_EXIT_OUTPUT && !stop) {
            fprintf(stderr, "elbowsim: sweep: stopping at the output error (rerun to resume)\n");
            stop = 1;
        }
        if (run_interrupted() && !stop) stop = 1;
        if (stop)
            for (int s = 0; s < o->jobs; s++)
                if (pids[s]) kill(pids[s], SIGTERM);
    }
    free(pids);
    free(first);
    free(count);
    return first_rc;
}

/* ---------------------------------------------------------------- Slurm --- */

/* a shell word in single quotes */
static void shq(FILE *f, const char *s) {
    fputc('\'', f);
    for (; *s; s++) {
        if (*s == '\'') fputs("'\\''", f);
        else fputc(*s, f);
    }
    fputc('\'', f);
}

static int write_slurm(const SweepOptions *o, const SweepDesign *d, const char *dir, const long *todo, long ntodo,
                       char *script, size_t cap, ElbowError *err) {
    char exe[PATH_MAX], scene[PATH_MAX], cwd[PATH_MAX], adir[PATH_MAX], sdir[PATH_MAX + 20], logs[PATH_MAX + 40];
    if (self_exe(exe, sizeof exe)) return elbow_fail(err, ELBOW_EXIT_INTERNAL, "cannot find this program (/proc/self/exe)");
    if (!realpath(o->run.scene_path, scene) || !getcwd(cwd, sizeof cwd) || !realpath(dir, adir))
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "cannot resolve the scene, the sweep folder or the working folder: %s",
                          strerror(errno));
    snprintf(sdir, sizeof sdir, "%s/slurm", adir);
    snprintf(logs, sizeof logs, "%s/logs", sdir);
    if ((mkdir(sdir, 0777) != 0 && errno != EEXIST) || (mkdir(logs, 0777) != 0 && errno != EEXIST))
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot create: %s", logs, strerror(errno));
    /* submission n: array_<n>.sbatch and todo_<n>.txt (the rows it runs, one per line) */
    char todo_path[PATH_MAX + 80];
    int n = 0;
    for (;; n++) {
        snprintf(script, cap, "%s/array_%03d.sbatch", sdir, n);
        snprintf(todo_path, sizeof todo_path, "%s/todo_%03d.txt", sdir, n);
        struct stat st;
        if (lstat(script, &st) != 0 && lstat(todo_path, &st) != 0) break;
        if (n > 9999) return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: too many submissions", sdir);
    }
    FILE *t = output_fopen_new(todo_path);
    if (!t) return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot create: %s", todo_path, strerror(errno));
    for (long i = 0; i < ntodo; i++) fprintf(t, "%ld\n", todo[i]);
    if (output_fclose_checked(t, todo_path, err)) return err->code;
    int chunk = o->chunk > 0 ? o->chunk : 1;
    long ntasks = (ntodo + chunk - 1) / chunk;
    char tmp[PATH_MAX + 120];
    snprintf(tmp, sizeof tmp, "%s.tmp-%ld", script, (long)getpid());
    FILE *f = output_fopen_new(tmp);
    if (!f) return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot create: %s", tmp, strerror(errno));
    fprintf(f, "#!/bin/bash\n# elbowsim sweep %s: %ld of %ld rows, %d per array task (written by elbowsim sweep --slurm)\n",
            d->def->file, ntodo, d->nruns, chunk);
    fprintf(f, "#SBATCH --job-name=elbowsim-%.60s\n", strrchr(adir, '/') ? strrchr(adir, '/') + 1 : adir);
    fprintf(f, "#SBATCH --array=0-%ld", ntasks - 1);
    if (o->max_parallel > 0) fprintf(f, "%%%d", o->max_parallel);
    fprintf(f, "\n#SBATCH --ntasks=1\n#SBATCH --cpus-per-task=1\n");
    fprintf(f, "#SBATCH --output=%s/%%A_%%a.out\n", logs);
    if (o->slurm_opts) {
        /* each option its own #SBATCH line */
        const char *s = o->slurm_opts;
        while (*s) {
            while (*s == ' ' || *s == '\t') s++;
            size_t w = strcspn(s, " \t");
            if (w) fprintf(f, "#SBATCH %.*s\n", (int)w, s);
            s += w;
        }
    }
    fputs("set -u\ncd ", f);
    shq(f, cwd);
    fputs(" || exit 1\n", f);
    fprintf(f, "first=$(( SLURM_ARRAY_TASK_ID * %d + 1 ))\nlast=$(( first + %d - 1 ))\n", chunk, chunk);
    /* the task's rows in one process (one start-up for all of them) */
    fputs("rows=$(sed -n \"${first},${last}p\" ", f);
    shq(f, todo_path);
    fputs(" | paste -sd, -)\n[ -n \"$rows\" ] || exit 0\n", f);
    shq(f, exe);
    fputs(" run ", f);
    shq(f, scene);
    for (int i = 0; i < o->run.noverrides; i++) {
        fputs(" --set ", f);
        shq(f, o->run.overrides[i]);
    }
    fputs(" --sweep-index \"$rows\" --quiet", f);
    if (!o->run.plots) fputs(" --no-plots", f);
    if (o->run.allow_large) fputs(" --allow-large", f);
    fputs("\n", f);
    if (output_fclose_checked(f, tmp, err)) return err->code;
    if (chmod(tmp, 0755) != 0 || output_rename_noreplace(tmp, script) != 0) {
        int e = errno;
        unlink(tmp);
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "%s: cannot put in place: %s", script, strerror(e));
    }
    return 0;
}

/* sbatch --parsable <script>; the job id into id */
static int submit(const char *script, char *id, size_t cap, ElbowError *err) {
    int fds[2];
    if (pipe(fds)) return elbow_fail(err, ELBOW_EXIT_INTERNAL, "pipe: %s", strerror(errno));
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[1], STDOUT_FILENO);
    posix_spawn_file_actions_addclose(&fa, fds[0]);
    const char *argv[] = {"sbatch", "--parsable", script, NULL};
    pid_t pid;
    int e = posix_spawnp(&pid, "sbatch", &fa, NULL, (char *const *)argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    close(fds[1]);
    if (e) {
        close(fds[0]);
        return elbow_fail(err, ELBOW_EXIT_USAGE, "cannot run sbatch (%s): is Slurm installed here? The script is %s",
                          strerror(e), script);
    }
    size_t n = 0;
    ssize_t got;
    while (n + 1 < cap && (got = read(fds[0], id + n, cap - 1 - n)) > 0) n += (size_t)got;
    id[n] = '\0';
    close(fds[0]);
    int status;
    while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    id[strcspn(id, ";\n")] = '\0';
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || !id[0])
        return elbow_fail(err, ELBOW_EXIT_USAGE, "sbatch %s failed (exit %d)", script,
                          WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    return 0;
}

/* ------------------------------------------------------------- the sweep --- */

int sweep_run(const SweepOptions *o, ElbowError *err) {
    ElbowModel *m = calloc(1, sizeof *m);
    if (!m) return elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    SweepDesign d;
    memset(&d, 0, sizeof d);
    long *todo = NULL;
    char dir[2 * ELBOW_PATH_MAX + 8];
    int rc = load_design(&o->run, m, &d, err);
    /* every row is checked before anything is written */
    if (!rc) rc = sweep_check(o->run.scene_path, o->run.overrides, o->run.noverrides, m, err);
    if (!rc && run_interrupted()) rc = elbow_fail(err, ELBOW_EXIT_INTERRUPTED, "interrupted by signal while checking the design");
    elbow_interrupt_set_loading(0);
    if (!rc) rc = sweep_folder_prepare(m, &d, &o->run, o->run.force, dir, sizeof dir, err);
    if (!rc) {
        todo = malloc((size_t)d.nruns * sizeof *todo);
        if (!todo) rc = elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
    }
    long ntodo = 0, nrunning = 0;
    for (long r = 0; !rc && r < d.nruns; r++) {
        char folder[160];
        sweep_design_folder(&d, r, folder, sizeof folder);
        SweepRowState st = sweep_row_state(dir, folder, NULL, 0);
        if (st == SWEEP_ROW_RUNNING) nrunning++;
        else if (st != SWEEP_ROW_DONE) todo[ntodo++] = r;
    }
    if (!rc && !o->run.quiet)
        printf("elbowsim: sweep %s: %ld runs (%s design), %ld done, %ld running elsewhere, %ld to run\n", dir, d.nruns,
               sweep_design_names[d.def->design], d.nruns - ntodo - nrunning, nrunning, ntodo);
    if (!rc && o->slurm) {
        if (ntodo == 0) {
            if (!o->run.quiet) printf("elbowsim: nothing to submit: every row is done or running\n");
        } else {
            char script[PATH_MAX + 40];
            rc = write_slurm(o, &d, dir, todo, ntodo, script, sizeof script, err);
            if (!rc && o->submit) {
                char id[128];
                rc = submit(script, id, sizeof id, err);
                if (!rc) {
                    char jobs[ELBOW_PATH_MAX * 2 + 40];
                    snprintf(jobs, sizeof jobs, "%s/slurm/jobs.txt", dir);
                    int fd = open(jobs, O_WRONLY | O_CREAT | O_APPEND | O_NOFOLLOW | O_CLOEXEC, 0666);
                    if (fd >= 0) {
                        dprintf(fd, "%s %s %ld\n", id, strrchr(script, '/') + 1, ntodo);
                        close(fd);
                    }
                    if (!o->run.quiet)
                        printf("elbowsim: submitted Slurm job %s: %ld rows; follow with `elbowsim sweep-status %s`, then "
                               "`elbowsim gather %s`\n", id, ntodo, dir, dir);
                }
            } else if (!rc && !o->run.quiet) {
                printf("elbowsim: wrote %s (%ld rows); submit it with: sbatch %s\n", script, ntodo, script);
            }
        }
        sweep_design_free(&d);
        free(todo);
        model_free(m);
        free(m);
        return rc;
    }
    long ndone = 0, nfailed = 0;
    int run_rc = 0;
    if (!rc) run_rc = run_local(o, &d, dir, todo, ntodo, &ndone, &nfailed, err);
    int interrupted = run_interrupted();
    RunStatus status = RUN_COMPLETE;
    if (!rc) {
        long left = 0;
        for (long r = 0; r < d.nruns; r++) {
            char folder[160];
            sweep_design_folder(&d, r, folder, sizeof folder);
            left += sweep_row_state(dir, folder, NULL, 0) != SWEEP_ROW_DONE;
        }
        status = interrupted ? RUN_INTERRUPTED : left ? RUN_FAILED : RUN_COMPLETE;
        ElbowError merr = {0, ""};
        set_sweep_status(dir, &d, o->run.scene_path, status, &merr);
        if (o->gather && !interrupted) {
            GatherOptions g = {0};
            g.plots = o->run.plots;
            g.quiet = o->run.quiet;
            ElbowError gerr = {0, ""};
            if (gather_sweep(dir, &g, &gerr)) {
                fprintf(stderr, "elbowsim: warning: gathering %s: %s\n", dir, gerr.msg);
                if (!run_rc) run_rc = gerr.code;
            }
        }
        if (interrupted)
            rc = elbow_fail(err, ELBOW_EXIT_INTERRUPTED, "sweep interrupted by signal: %ld rows left in %s (rerun the same command to resume)",
                            left, dir);
        else if (left)
            rc = elbow_fail(err, run_rc ? run_rc : ELBOW_EXIT_SIM_FAULT,
                            "sweep %s: %ld of %ld rows did not complete (see `elbowsim sweep-status %s`; rerun to retry them)",
                            dir, left, d.nruns, dir);
        else if (run_rc)
            rc = err->code ? err->code : run_rc;
        if (!rc && !o->run.quiet)
            printf("elbowsim: sweep of %ld runs done; outputs: %s/ (design.csv, sweep.csv, sweep_*.png, one folder per row)\n",
                   d.nruns, dir);
    }
    sweep_design_free(&d);
    free(todo);
    model_free(m);
    free(m);
    return rc;
}

