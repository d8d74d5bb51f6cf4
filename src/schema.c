/* schema: the generic machinery over SchemaSection tables (schema.h) that needs no YAML
 * parser: defaults, unit conversion, the YAML writer, checks of an in-memory struct and the
 * reference. Reading a YAML tree is schema_read.c; the scene's tables are scene_schema.c. */
#include "schema.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define FIELD(obj, k) ((void *)((char *)(obj) + (k)->offset))
#define CFIELD(obj, k) ((const void *)((const char *)(obj) + (k)->offset))

/* ------------------------------------------------------------------- numbers --- */

static double key_scale(const SchemaKey *k) { return k->scale == 0.0 ? 1.0 : k->scale; }

/* 1/scale when it is a whole number (mV -> V is a division by 1000, exactly rounded) */
static double whole_inverse(double s) {
    double inv = 1.0 / s;
    return (inv >= 2.0 && inv == floor(inv) && inv < 1e15) ? inv : 0.0;
}

double schema_to_stored(const SchemaKey *k, double v) {
    double s = key_scale(k);
    if (s == 1.0) return v;
    double inv = whole_inverse(s);
    return inv ? v / inv : v * s;
}

/* the file value whose conversion gives back exactly `stored` (when one exists nearby) and,
 * of those, the shortest to write (145, not 145.00000000000003), so that the resolved scene
 * reproduces the model bit for bit and reads like the scene it came from */
double schema_to_file(const SchemaKey *k, double x) {
    double s = key_scale(k);
    if (s == 1.0 || !isfinite(x)) return x;
    double inv = whole_inverse(s);
    double f = inv ? x * inv : x / s;
    double best = f;
    size_t best_len = 1000;
    double up = f, down = f;
    for (int i = 0; i <= 8; i++) {
        const double c[2] = {up, down};
        for (int j = 0; j < 2; j++) {
            if (schema_to_stored(k, c[j]) != x) continue;
            char t[40];
            schema_format_double(c[j], t, sizeof t);
            if (strlen(t) < best_len) {
                best = c[j];
                best_len = strlen(t);
            }
        }
        up = nextafter(up, INFINITY);
        down = nextafter(down, -INFINITY);
    }
    return best;
}

void schema_format_double(double v, char *out, size_t n) {
    if (isnan(v)) {
        snprintf(out, n, "nan");
        return;
    }
    if (isinf(v)) {
        snprintf(out, n, v > 0 ? "inf" : "-inf");
        return;
    }
    if (v == floor(v) && fabs(v) < 1e17) { /* whole numbers in full: 1000001, not 1e+06 */
        snprintf(out, n, "%.0f", v);
        return;
    }
    for (int p = 1; p <= 17; p++) {
        snprintf(out, n, "%.*g", p, v);
        if (strtod(out, NULL) == v) return;
    }
}

const SchemaKey *schema_find(const SchemaSection *s, const char *name) {
    for (int i = 0; i < s->nkeys; i++)
        if (!strcmp(s->keys[i].name, name)) return &s->keys[i];
    return NULL;
}

int schema_has_range(const SchemaKey *k) {
    return !(k->flags & SCHEMA_NO_RANGE) && !(k->lo == 0 && k->hi == 0);
}

/* "a number in (0, 30000] kg/m^3" */
void schema_range_text(const SchemaKey *k, char *out, size_t n) {
    const char *unit = k->unit ? k->unit : "";
    if (!schema_has_range(k)) {
        snprintf(out, n, "a finite number%s%s", unit[0] ? " in " : "", unit);
        return;
    }
    if (k->flags & SCHEMA_AUTO) {
        SchemaKey plain = *k;
        plain.flags &= ~SCHEMA_AUTO;
        char r[160];
        schema_range_text(&plain, r, sizeof r);
        snprintf(out, n, "%s, or auto", r);
        return;
    }
    char lo[32], hi[32];
    snprintf(lo, sizeof lo, "%g", k->lo);
    snprintf(hi, sizeof hi, "%g", k->hi);
    snprintf(out, n, "a number in %s%s, %s%s%s%s", (k->flags & SCHEMA_LO_OPEN) ? "(" : "[",
             k->lo <= -1e299 ? "-inf" : lo, k->hi >= 1e299 ? "inf" : hi,
             (k->flags & SCHEMA_HI_OPEN) ? ")" : "]", unit[0] ? " " : "", unit);
}

int schema_in_range(const SchemaKey *k, double v) {
    if (!isfinite(v)) return 0;
    if (!schema_has_range(k)) return 1;
    int below = (k->flags & SCHEMA_LO_OPEN) ? !(v > k->lo) : !(v >= k->lo);
    int above = (k->flags & SCHEMA_HI_OPEN) ? !(v < k->hi) : !(v <= k->hi);
    return !below && !above;
}

void schema_list_names(const char *const *names, int n, char *out, size_t size) {
    out[0] = 0;
    for (int i = 0; i < n; i++) {
        strncat(out, names[i], size - strlen(out) - 3);
        if (i + 1 < n) strncat(out, ", ", size - strlen(out) - 1);
    }
}

void schema_defaults(const SchemaSection *s, void *obj) {
    for (int i = 0; i < s->nkeys; i++) {
        const SchemaKey *k = &s->keys[i];
        void *f = FIELD(obj, k);
        switch (k->type) {
        case SCHEMA_NUMBER: *(double *)f = schema_to_stored(k, k->def[0]); break;
        case SCHEMA_INT:
        case SCHEMA_BOOL:
        case SCHEMA_ENUM:
        case SCHEMA_REF: *(int *)f = (int)k->def[0]; break;
        case SCHEMA_VEC:
            for (int c = 0; c < k->count; c++) ((double *)f)[c] = schema_to_stored(k, k->def[c]);
            break;
        case SCHEMA_STRING: snprintf((char *)f, (size_t)k->count, "%s", k->def_text ? k->def_text : ""); break;
        case SCHEMA_SECTION: schema_defaults(k->sub, f); break;
        case SCHEMA_CUSTOM: break;
        }
        if (k->flags & (SCHEMA_SET_FLAG | SCHEMA_AUTO)) *(int *)((char *)obj + k->set_offset) = 0;
    }
}

/* -------------------------------------------------------------------- writing --- */

void schema_write_string(FILE *f, const char *s) {
    fputc('"', f);
    for (const unsigned char *p = (const unsigned char *)s; *p; p++) {
        unsigned c = *p;
        if (c == '"') fputs("\\\"", f);
        else if (c == '\\') fputs("\\\\", f);
        else if (c == '\n') fputs("\\n", f);
        else if (c == '\t') fputs("\\t", f);
        else if (c == '\r') fputs("\\r", f);
        else if (c < 0x20 || c == 0x7f) fprintf(f, "\\x%02x", c);
        else if (c == 0xc2 && p[1] == 0x85) { /* U+0085 next line: a YAML line break */
            fputs("\\N", f);
            p++;
        } else if (c == 0xe2 && p[1] == 0x80 && (p[2] == 0xa8 || p[2] == 0xa9)) { /* U+2028/2029 */
            fputs(p[2] == 0xa8 ? "\\L" : "\\P", f);
            p += 2;
        } else if (c == 0xef && p[1] == 0xbb && p[2] == 0xbf) { /* byte order mark */
            fputs("\\uFEFF", f);
            p += 2;
        } else fputc((int)c, f);
    }
    fputc('"', f);
}

static void write_number(FILE *f, const SchemaKey *k, double stored) {
    char t[40];
    schema_format_double(schema_to_file(k, stored), t, sizeof t);
    fputs(t, f);
}

int schema_write(FILE *f, const SchemaSection *s, const void *obj, int indent, int dash,
                 const SchemaWriter *wr) {
    int first = 1;
    for (int i = 0; i < s->nkeys; i++) {
        const SchemaKey *k = &s->keys[i];
        const void *v = CFIELD(obj, k);
        if (k->flags & SCHEMA_DOC_ONLY) continue;
        if ((k->flags & SCHEMA_SET_FLAG) && !*(const int *)((const char *)obj + k->set_offset)) continue;
        if (k->type == SCHEMA_REF && *(const int *)v < 0) continue;
        if (wr && wr->omit && wr->omit(wr->ctx, s, k, obj)) continue;
        if (k->type == SCHEMA_CUSTOM && !(wr && wr->custom)) continue;
        if (dash && first) fprintf(f, "%*s- %s:", indent - 2, "", k->name);
        else fprintf(f, "%*s%s:", indent, "", k->name);
        first = 0;
        switch (k->type) {
        case SCHEMA_NUMBER:
            fputc(' ', f);
            write_number(f, k, *(const double *)v);
            break;
        case SCHEMA_INT: fprintf(f, " %d", *(const int *)v); break;
        case SCHEMA_BOOL: fprintf(f, " %s", *(const int *)v ? "true" : "false"); break;
        case SCHEMA_ENUM: {
            int e = *(const int *)v;
            fprintf(f, " %s", e >= 0 && e < k->nvalues ? k->values[e] : "?");
            break;
        }
        case SCHEMA_VEC:
            fputs(" [", f);
            for (int c = 0; c < k->count; c++) {
                if (c) fputs(", ", f);
                write_number(f, k, ((const double *)v)[c]);
            }
            fputc(']', f);
            break;
        case SCHEMA_STRING:
            fputc(' ', f);
            schema_write_string(f, (const char *)v);
            break;
        case SCHEMA_REF: {
            const char *name = wr && wr->ref_name ? wr->ref_name(wr->ctx, k, *(const int *)v) : NULL;
            fputc(' ', f);
            if (name) schema_write_string(f, name);
            else fprintf(f, "%d", *(const int *)v);
            break;
        }
        case SCHEMA_SECTION:
            fputc('\n', f);
            if (schema_write(f, k->sub, v, indent + 2, 0, wr)) return -1;
            continue;
        case SCHEMA_CUSTOM:
            if (wr->custom(wr->ctx, f, s, k, obj, indent)) return -1;
            continue;
        }
        fputc('\n', f);
    }
    if (first && dash) fprintf(f, "%*s- {}\n", indent - 2, "");
    return ferror(f) ? -1 : 0;
}

/* ------------------------------------------------------------------- checking --- */

int schema_check_struct(const SchemaSection *s, const void *obj, const char *prefix, ElbowError *err) {
    for (int i = 0; i < s->nkeys; i++) {
        const SchemaKey *k = &s->keys[i];
        const void *v = CFIELD(obj, k);
        char kp[300], expect[200], got[40];
        snprintf(kp, sizeof kp, "%s%s%s", prefix, prefix[0] ? "." : "", k->name);
        schema_range_text(k, expect, sizeof expect);
        switch (k->type) {
        case SCHEMA_NUMBER: {
            double x = schema_to_file(k, *(const double *)v);
            if ((k->flags & SCHEMA_OPTIONAL) && !isfinite(x)) break;
            if (!schema_in_range(k, x)) {
                schema_format_double(x, got, sizeof got);
                return elbow_fail(err, ELBOW_EXIT_SCENE, "%s: expected %s, got %s", kp, expect, got);
            }
            break;
        }
        case SCHEMA_INT: {
            int x = *(const int *)v;
            if (!schema_in_range(k, (double)x)) return elbow_fail(err, ELBOW_EXIT_SCENE, "%s: expected %s, got %d", kp, expect, x);
            break;
        }
        case SCHEMA_BOOL:
            if (*(const int *)v != 0 && *(const int *)v != 1)
                return elbow_fail(err, ELBOW_EXIT_SCENE, "%s: expected true or false (0 or 1), got %d", kp, *(const int *)v);
            break;
        case SCHEMA_ENUM: {
            int e = *(const int *)v;
            if (e < 0 || e >= k->nvalues) {
                char list[400];
                schema_list_names(k->values, k->nvalues, list, sizeof list);
                return elbow_fail(err, ELBOW_EXIT_SCENE, "%s: expected one of %s (got enum value %d)", kp, list, e);
            }
            break;
        }
        case SCHEMA_VEC:
            for (int c = 0; c < k->count; c++) {
                double x = schema_to_file(k, ((const double *)v)[c]);
                if (!schema_in_range(k, x)) {
                    schema_format_double(x, got, sizeof got);
                    return elbow_fail(err, ELBOW_EXIT_SCENE, "%s[%d]: expected %s, got %s", kp, c, expect, got);
                }
            }
            break;
        case SCHEMA_SECTION:
            if (schema_check_struct(k->sub, v, kp, err)) return err->code;
            break;
        case SCHEMA_STRING:
        case SCHEMA_REF:
        case SCHEMA_CUSTOM: break;
        }
    }
    return 0;
}

/* ----------------------------------------------------------------------- docs --- */

static void doc_default(const SchemaKey *k, char *out, size_t n) {
    char t[40];
    out[0] = 0;
    if (k->def_text && k->type != SCHEMA_STRING) {
        snprintf(out, n, "%s", k->def_text);
        return;
    }
    if (k->flags & SCHEMA_REQUIRED) {
        snprintf(out, n, "required");
        return;
    }
    if (k->flags & SCHEMA_OPTIONAL) {
        snprintf(out, n, "none");
        return;
    }
    switch (k->type) {
    case SCHEMA_NUMBER:
    case SCHEMA_INT: schema_format_double(k->def[0], out, n); break;
    case SCHEMA_BOOL: snprintf(out, n, "%s", k->def[0] != 0 ? "true" : "false"); break;
    case SCHEMA_ENUM: snprintf(out, n, "%s", k->values[(int)k->def[0]]); break;
    case SCHEMA_REF: snprintf(out, n, "none"); break;
    case SCHEMA_STRING: snprintf(out, n, "%s", k->def_text && k->def_text[0] ? k->def_text : ""); break;
    case SCHEMA_VEC:
        snprintf(out, n, "[");
        for (int c = 0; c < k->count; c++) {
            schema_format_double(k->def[c], t, sizeof t);
            strncat(out, t, n - strlen(out) - 1);
            strncat(out, c + 1 < k->count ? ", " : "]", n - strlen(out) - 1);
        }
        break;
    case SCHEMA_SECTION:
    case SCHEMA_CUSTOM: break;
    }
}

static void doc_range(const SchemaKey *k, char *out, size_t n) {
    out[0] = 0;
    char r[200] = "";
    SchemaType t = k->type == SCHEMA_CUSTOM ? k->value_type : k->type;
    if (t == SCHEMA_ENUM) schema_list_names(k->values, k->nvalues, r, sizeof r);
    else if ((t == SCHEMA_NUMBER || t == SCHEMA_INT || t == SCHEMA_VEC) && schema_has_range(k)) {
        char lo[32], hi[32]; /* as in the messages */
        snprintf(lo, sizeof lo, "%g", k->lo);
        snprintf(hi, sizeof hi, "%g", k->hi);
        snprintf(r, sizeof r, "%s%s, %s%s%s", (k->flags & SCHEMA_LO_OPEN) ? "(" : "[", lo, hi,
                 (k->flags & SCHEMA_HI_OPEN) ? ")" : "]", t == SCHEMA_VEC ? " each" : "");
    }
    if (k->doc_range && r[0]) snprintf(out, n, "%s; %s", r, k->doc_range);
    else snprintf(out, n, "%s", k->doc_range ? k->doc_range : r);
}

typedef struct {
    FILE *f;
    int markdown;
} Doc;

static void doc_row(Doc *d, const char *prefix, const SchemaKey *k) {
    char def[200], range[400];
    doc_default(k, def, sizeof def);
    doc_range(k, range, sizeof range);
    const char *unit = k->unit ? k->unit : "";
    if (d->markdown)
        fprintf(d->f, "| `%s%s` | %s | %s | %s | %s |\n", prefix, k->name, unit, def, range, k->help ? k->help : "");
    else
        fprintf(d->f, "  %s%s  [%s]  default %s  %s\n      %s\n", prefix, k->name, unit[0] ? unit : "-",
                def[0] ? def : "-", range, k->help ? k->help : "");
}

/* one row per key of s; a nested section gets its own header after these rows */
static void doc_keys(Doc *d, const SchemaSection *s, const char *prefix) {
    for (int i = 0; i < s->nkeys; i++)
        if (!s->keys[i].sub) doc_row(d, prefix, &s->keys[i]);
}

static void doc_section(Doc *d, const SchemaSection *s);

/* the nested sections and the element sections of s's named maps and lists, in order */
static void doc_children(Doc *d, const SchemaSection *s) {
    for (int i = 0; i < s->nkeys; i++) {
        const SchemaKey *k = &s->keys[i];
        if (k->type == SCHEMA_SECTION || (k->type == SCHEMA_CUSTOM && k->sub)) doc_section(d, k->sub);
    }
}

static void doc_section(Doc *d, const SchemaSection *s) {
    if (d->markdown) fprintf(d->f, "| **%s** | | | | %s |\n", s->name, s->help ? s->help : "");
    else fprintf(d->f, "\n%s\n  %s\n", s->name, s->help ? s->help : "");
    doc_keys(d, s, ".");
    doc_children(d, s);
}

void schema_markdown(FILE *f, const SchemaSection *root) {
    Doc d = {f, 1};
    fprintf(f, "| key | unit | default | range / values | meaning |\n|---|---|---|---|---|\n");
    doc_keys(&d, root, "");
    doc_children(&d, root);
}

void schema_text(FILE *f, const SchemaSection *root) {
    Doc d = {f, 0};
    fprintf(f, "elbowsim scene keys: name [unit] default range, then what it means\n");
    doc_keys(&d, root, "");
    doc_children(&d, root);
}
