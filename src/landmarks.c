/* landmarks: 3D Slicer markups files (.mrk.json, .fcsv) -> LandmarkDef; see landmarks.h. */
#include "landmarks.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "stree.h"

#define FCSV_MAX_BYTES (4L << 20) /* a landmark file is small: refuse anything larger */

static int ends_with(const char *s, const char *suffix) {
    size_t a = strlen(s), b = strlen(suffix);
    if (a < b) return 0;
    for (size_t i = 0; i < b; i++)
        if (tolower((unsigned char)s[a - b + i]) != suffix[i]) return 0;
    return 1;
}

/* a point given in `from` (1 = LPS, 0 = RAS) into `to`: LPS = RAS with x and y negated */
static void convert(double p[3], int from_lps, MeshCoordinates to) {
    int to_lps = to == MESH_COORDS_LPS;
    if (from_lps != to_lps) p[0] = -p[0], p[1] = -p[1];
}

static int add_point(LandmarkDef *out, int max, int *n, const char *label, const double p[3], const char *file,
                     int line, int col, ElbowError *err) {
    if (*n >= max)
        return elbow_fail(err, ELBOW_EXIT_SCENE, "%s:%d:%d: more than %d landmarks in one file", file, line, col, max);
    LandmarkDef *l = &out[(*n)++];
    memset(l, 0, sizeof *l);
    if (!label[0] || strlen(label) >= sizeof l->name)
        return elbow_fail(err, ELBOW_EXIT_SCENE, "%s:%d:%d: a landmark needs a label of 1 to %d characters (its name, e.g. "
                          "trochlea_centre)", file, line, col, (int)sizeof l->name - 1);
    snprintf(l->name, sizeof l->name, "%s", label);
    memcpy(l->file_point, p, sizeof l->file_point);
    if (snprintf(l->where, sizeof l->where, "%s:%d:%d", file, line, col) >= (int)sizeof l->where)
        l->where[sizeof l->where - 1] = '\0';
    return 0;
}

/* ------------------------------------------------------------------ .mrk.json --- */

static int json_fail(ElbowError *err, const SNode *n, const char *what) {
    return elbow_fail(err, ELBOW_EXIT_SCENE, "%s:%d:%d: Slicer markups file: %s", n->file, n->line, n->col, what);
}

static int read_mrk_json(const char *path, MeshCoordinates coords, LandmarkDef *out, int max, int *n, ElbowError *err) {
    SNode *root = stree_load_json(path, err);
    if (!root) return err->code ? err->code : ELBOW_EXIT_SCENE;
    int rc = 0;
    SNode *markups = root->kind == SN_MAP ? stree_get(root, "markups") : NULL;
    if (!markups || markups->kind != SN_SEQ) {
        rc = json_fail(err, root, "expected an object with a \"markups\" list (3D Slicer markups JSON, .mrk.json)");
        goto done;
    }
    for (SNode *mk = markups->child; mk && !rc; mk = mk->next) {
        if (mk->kind != SN_MAP) {
            rc = json_fail(err, mk, "each entry of \"markups\" must be an object");
            break;
        }
        SNode *type = stree_get(mk, "type");
        if (type && (type->kind != SN_SCALAR || strcmp(type->text, "Fiducial"))) {
            rc = elbow_fail(err, ELBOW_EXIT_SCENE,
                            "%s:%d:%d: Slicer markups file: markup type '%s'; landmarks come from a point list "
                            "(type \"Fiducial\")",
                            type->file, type->line, type->col, type->kind == SN_SCALAR ? type->text : "?");
            break;
        }
        int lps = 1; /* the schema's default */
        SNode *cs = stree_get(mk, "coordinateSystem");
        if (cs) {
            if (cs->kind == SN_SCALAR && !strcmp(cs->text, "LPS")) lps = 1;
            else if (cs->kind == SN_SCALAR && !strcmp(cs->text, "RAS")) lps = 0;
            else {
                rc = json_fail(err, cs, "coordinateSystem must be \"LPS\" or \"RAS\"");
                break;
            }
        }
        SNode *cps = stree_get(mk, "controlPoints");
        if (!cps || cps->kind != SN_SEQ) {
            rc = json_fail(err, mk, "a markup needs a \"controlPoints\" list");
            break;
        }
        for (SNode *cp = cps->child; cp && !rc; cp = cp->next) {
            if (cp->kind != SN_MAP) {
                rc = json_fail(err, cp, "each control point must be an object");
                break;
            }
            SNode *st = stree_get(cp, "positionStatus");
            if (st && st->kind == SN_SCALAR && strcmp(st->text, "defined")) continue; /* not placed */
            SNode *label = stree_get(cp, "label"), *pos = stree_get(cp, "position");
            if (!label || label->kind != SN_SCALAR) {
                rc = json_fail(err, cp, "a control point needs a \"label\" (the landmark's name)");
                break;
            }
            if (!pos || pos->kind != SN_SEQ || stree_count(pos) != 3) {
                rc = json_fail(err, pos ? pos : cp, "a control point needs \"position\": [x, y, z]");
                break;
            }
            double p[3];
            int k = 0;
            for (SNode *v = pos->child; v; v = v->next, k++) {
                char *end;
                errno = 0;
                p[k] = v->kind == SN_SCALAR ? strtod(v->text, &end) : NAN;
                if (v->kind != SN_SCALAR || end == v->text || *end || !isfinite(p[k])) {
                    rc = json_fail(err, v, "a position coordinate must be a finite number");
                    break;
                }
            }
            if (rc) break;
            convert(p, lps, coords);
            rc = add_point(out, max, n, label->text, p, label->file, label->line, label->col, err);
        }
    }
done:
    stree_free(root);
    return rc;
}

/* ---------------------------------------------------------------------- .fcsv --- */

/* splits a CSV line in place: fields separated by ',', a field may be "double quoted" */
static int split_csv(char *line, char **fields, int *cols, int max) {
    int n = 0;
    char *p = line;
    for (;;) {
        if (n >= max) return n;
        char *start = p;
        if (*p == '"') { /* a quoted field: "" is a quote */
            char *w = p;
            p++;
            while (*p) {
                if (*p == '"') {
                    if (p[1] == '"') {
                        *w++ = '"';
                        p += 2;
                        continue;
                    }
                    p++;
                    break;
                }
                *w++ = *p++;
            }
            char *q = p;
            while (*q && *q != ',') q++;
            *w = '\0'; /* w < p <= q: nothing still to read is overwritten */
            p = q;
        } else {
            while (*p && *p != ',') p++;
        }
        cols[n] = (int)(start - line) + 1;
        fields[n++] = start;
        if (!*p) break;
        *p++ = '\0';
    }
    return n;
}

static char *trim(char *s) {
    while (isspace((unsigned char)*s)) s++;
    size_t l = strlen(s);
    while (l && isspace((unsigned char)s[l - 1])) s[--l] = '\0';
    return s;
}

static int read_fcsv(const char *path, MeshCoordinates coords, LandmarkDef *out, int max, int *n, ElbowError *err) {
    FILE *f = fopen(path, "r");
    if (!f) return elbow_fail(err, ELBOW_EXIT_SCENE, "%s: cannot open landmark file: %s", path, strerror(errno));
    static const char *const legacy[] = {"id", "x", "y", "z", "ow", "ox", "oy", "oz", "vis", "sel", "lock", "label", "desc", "associatedNodeID"};
    char colnames[64][64];
    int ncolnames = 14;
    for (int i = 0; i < 14; i++) snprintf(colnames[i], sizeof colnames[i], "%s", legacy[i]);
    int lps = 0, have_data = 0, rc = 0, lineno = 0;
    char line[4096];
    while (!rc && fgets(line, sizeof line, f)) {
        lineno++;
        size_t len = strlen(line);
        if (len == sizeof line - 1 && line[len - 1] != '\n') {
            rc = elbow_fail(err, ELBOW_EXIT_SCENE, "%s:%d:1: line longer than %d characters", path, lineno, (int)sizeof line - 2);
            break;
        }
        char *s = trim(line);
        if (!*s) continue;
        if (*s == '#') {
            char *eq = strchr(s, '=');
            char key[64] = "";
            if (eq) {
                size_t kl = (size_t)(eq - s - 1);
                if (kl >= sizeof key) kl = sizeof key - 1;
                memcpy(key, s + 1, kl);
                key[kl] = '\0';
            }
            char *k = trim(key), *v = eq ? trim(eq + 1) : NULL;
            if (v && !strcmp(k, "CoordinateSystem")) {
                if (!strcmp(v, "LPS") || !strcmp(v, "1")) lps = 1;
                else if (!strcmp(v, "RAS") || !strcmp(v, "0")) lps = 0;
                else
                    rc = elbow_fail(err, ELBOW_EXIT_SCENE,
                                    "%s:%d:%d: CoordinateSystem = %.40s; expected LPS or RAS (or the legacy 1 = LPS, 0 = RAS)",
                                    path, lineno, (int)(v - line) + 1, v);
            } else if (v && !strcmp(k, "columns")) {
                char *fields[64];
                int cols[64];
                ncolnames = split_csv(v, fields, cols, 64);
                for (int i = 0; i < ncolnames; i++) snprintf(colnames[i], sizeof colnames[i], "%s", trim(fields[i]));
            }
            continue;
        }
        have_data = 1;
        int ix = -1, iy = -1, iz = -1, il = -1;
        for (int i = 0; i < ncolnames; i++) {
            if (!strcmp(colnames[i], "x")) ix = i;
            if (!strcmp(colnames[i], "y")) iy = i;
            if (!strcmp(colnames[i], "z")) iz = i;
            if (!strcmp(colnames[i], "label")) il = i;
        }
        if (ix < 0 || iy < 0 || iz < 0 || il < 0) {
            rc = elbow_fail(err, ELBOW_EXIT_SCENE, "%s:%d:1: the '# columns =' line must name x, y, z and label", path, lineno);
            break;
        }
        char *fields[64];
        int cols[64];
        int nf = split_csv(s, fields, cols, 64);
        int need = ix > iy ? ix : iy;
        if (iz > need) need = iz;
        if (il > need) need = il;
        if (nf <= need) {
            rc = elbow_fail(err, ELBOW_EXIT_SCENE, "%s:%d:1: %d fields; the columns line needs at least %d (x, y, z, label)",
                            path, lineno, nf, need + 1);
            break;
        }
        double p[3];
        const int idx[3] = {ix, iy, iz};
        for (int k = 0; k < 3 && !rc; k++) {
            char *end, *t = trim(fields[idx[k]]);
            p[k] = strtod(t, &end);
            if (end == t || *end || !isfinite(p[k]))
                rc = elbow_fail(err, ELBOW_EXIT_SCENE, "%s:%d:%d: %s: expected a finite number, got '%.40s'", path, lineno,
                                cols[idx[k]] + (int)(s - line), colnames[idx[k]], t);
        }
        if (rc) break;
        convert(p, lps, coords);
        rc = add_point(out, max, n, trim(fields[il]), p, path, lineno, cols[il] + (int)(s - line), err);
    }
    if (!rc && ferror(f)) rc = elbow_fail(err, ELBOW_EXIT_SCENE, "%s: read error", path);
    if (!rc && !have_data) rc = elbow_fail(err, ELBOW_EXIT_SCENE, "%s:%d:1: no landmarks in the file (only comment lines)", path, lineno + 1);
    fclose(f);
    return rc;
}

int landmarks_read_file(const char *path, MeshCoordinates coords, LandmarkDef *out, int max, int *n,
                        ElbowError *err) {
    *n = 0;
    struct stat st;
    if (stat(path, &st) != 0) return elbow_fail(err, ELBOW_EXIT_SCENE, "%s: landmark file not found", path);
    if (!S_ISREG(st.st_mode)) return elbow_fail(err, ELBOW_EXIT_SCENE, "%s: not a regular file", path);
    if (st.st_size > FCSV_MAX_BYTES)
        return elbow_fail(err, ELBOW_EXIT_SCENE, "%s: %lld bytes; a landmark file is at most %ld MiB", path,
                          (long long)st.st_size, FCSV_MAX_BYTES >> 20);
    if (ends_with(path, ".json")) return read_mrk_json(path, coords, out, max, n, err);
    if (ends_with(path, ".fcsv")) return read_fcsv(path, coords, out, max, n, err);
    return elbow_fail(err, ELBOW_EXIT_SCENE, "%s: unknown landmark file type; 3D Slicer markups .mrk.json or .fcsv", path);
}
