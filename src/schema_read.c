/* schema_read: a mapping of the position-carrying YAML tree (stree.h) -> its struct, through
 * its SchemaSection (schema.h): unknown keys with a did-you-mean, types, finiteness, ranges,
 * enums, required keys. Messages read
 *   scenes/x.yaml:12:7: model.bodies.ulna.density: expected a number in (0, 30000] kg/m^3, got -5 (out of range)
 */
#include "schema_read.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#define FIELD(obj, k) ((void *)((char *)(obj) + (k)->offset))

/* ------------------------------------------------------------------- messages --- */

static void child_path(const SchemaWalk *w, const char *key, char *out, size_t n) {
    if (!key || !key[0]) snprintf(out, n, "%.300s", w->path);
    else if (w->path[0]) snprintf(out, n, "%.300s.%.100s", w->path, key);
    else snprintf(out, n, "%.100s", key);
}

int schema_fail_at(SchemaWalk *w, const SNode *n, const char *key, const char *fmt, ...) {
    char kp[600];
    child_path(w, key, kp, sizeof kp);
    char what[1400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    return elbow_fail(w->err, ELBOW_EXIT_SCENE, "%s:%d:%d: %s: %s", n->file, n->line, n->col, kp, what);
}

void schema_push(SchemaWalk *w, const char *key, char *saved, size_t n) {
    snprintf(saved, n, "%s", w->path);
    char np[600];
    child_path(w, key, np, sizeof np);
    snprintf(w->path, sizeof w->path, "%.*s", (int)sizeof w->path - 1, np);
}

void schema_pop(SchemaWalk *w, const char *saved) { snprintf(w->path, sizeof w->path, "%s", saved); }

const char *schema_kind_name(const SNode *n) {
    if (n->kind == SN_MAP) return "a mapping";
    if (n->kind == SN_SEQ) return "a list";
    return n->quoted ? "a string" : "a scalar";
}

SNode *schema_take(const SNode *map, const char *key) {
    SNode *n = stree_get(map, key);
    if (n) n->used = 1;
    return n;
}

int schema_get_map(SchemaWalk *w, const SNode *parent, const char *key, SNode **out) {
    SNode *n = schema_take(parent, key);
    *out = NULL;
    if (!n) return 0;
    if (n->kind != SN_MAP)
        return schema_fail_at(w, n, key, "expected a mapping of keys, got %s", schema_kind_name(n));
    *out = n;
    return 0;
}


/* -------------------------------------------------------------------- reading --- */

int schema_number(SchemaWalk *w, const SchemaKey *k, const SNode *n, const char *name, double *out) {
    const char *s = n->kind == SN_SCALAR && !n->quoted ? n->text : NULL;
    double v = 0;
    int bad = 1, nonfinite = 0;
    if (s) {
        char *end = NULL;
        errno = 0;
        v = strtod(s, &end);
        bad = (end == s) || errno == ERANGE;
        while (end && *end && isspace((unsigned char)*end)) end++;
        if (end && *end) bad = 1;
        /* YAML spellings of infinity and NaN, and strtod's */
        if (!strcmp(s, ".inf") || !strcmp(s, "-.inf") || !strcmp(s, "+.inf") || !strcmp(s, ".Inf") ||
            !strcmp(s, ".nan") || !strcmp(s, ".NaN") || !strcmp(s, ".NAN") || !strcmp(s, "-.Inf"))
            nonfinite = 1;
        if (!bad && !isfinite(v)) nonfinite = 1;
        if (!bad && !nonfinite && schema_in_range(k, v)) { /* the common case: no message text built */
            *out = v;
            return 0;
        }
    }
    char expect[200];
    schema_range_text(k, expect, sizeof expect);
    if (!s) return schema_fail_at(w, n, name, "expected %s, got %s", expect, schema_kind_name(n));
    if (nonfinite)
        return schema_fail_at(w, n, name, "expected %s, got the non-finite value \"%.40s\"", expect, s);
    if (bad) return schema_fail_at(w, n, name, "expected %s, got \"%.60s\"", expect, s);
    char got[40];
    schema_format_double(v, got, sizeof got);
    return schema_fail_at(w, n, name, "expected %s, got %s (out of range)", expect, got);
}

static int read_bool(SchemaWalk *w, const SchemaKey *k, const SNode *n, int *out) {
    if (n->kind == SN_SCALAR && !n->quoted) {
        if (!strcmp(n->text, "true") || !strcmp(n->text, "yes") || !strcmp(n->text, "on")) {
            *out = 1;
            return 0;
        }
        if (!strcmp(n->text, "false") || !strcmp(n->text, "no") || !strcmp(n->text, "off")) {
            *out = 0;
            return 0;
        }
    }
    return schema_fail_at(w, n, k->name, "expected true or false, got %s",
                          n->kind == SN_SCALAR ? n->text : schema_kind_name(n));
}

static int read_enum(SchemaWalk *w, const SchemaKey *k, const SNode *s, int *out) {
    char list[400];
    schema_list_names(k->values, k->nvalues, list, sizeof list);
    if (s->kind == SN_SCALAR)
        for (int i = 0; i < k->nvalues; i++)
            if (strcmp(s->text, k->values[i]) == 0) {
                *out = i;
                return 0;
            }
    const char *sug = s->kind == SN_SCALAR ? stree_suggest(s->text, k->values, k->nvalues) : NULL;
    if (sug)
        return schema_fail_at(w, s, k->name, "expected one of %s, got \"%.60s\" (did you mean '%s'?)", list,
                              s->text, sug);
    return schema_fail_at(w, s, k->name, "expected one of %s, got %s%.60s%s", list,
                          s->kind == SN_SCALAR ? "\"" : "", s->kind == SN_SCALAR ? s->text : schema_kind_name(s),
                          s->kind == SN_SCALAR ? "\"" : "");
}

static int read_vec(SchemaWalk *w, const SchemaKey *k, const SNode *n, double *out) {
    const char *unit = k->unit ? k->unit : "";
    if (n->kind != SN_SEQ || stree_count(n) != k->count)
        return schema_fail_at(w, n, k->name, "expected a list of %d numbers%s%s, e.g. [%s], got %s", k->count,
                              unit[0] ? " in " : "", unit,
                              k->count == 2 ? "0, 1" : k->count == 3 ? "0, 0, 0" : "...",
                              n->kind == SN_SEQ ? "a list of another length" : schema_kind_name(n));
    int i = 0;
    for (const SNode *c = n->child; c; c = c->next, i++) {
        char sub[140];
        snprintf(sub, sizeof sub, "%s[%d]", k->name, i);
        double v;
        if (schema_number(w, k, c, sub, &v)) return w->err->code;
        out[i] = schema_to_stored(k, v);
    }
    return 0;
}

int schema_read_value(SchemaWalk *w, const SchemaKey *k, const SNode *n, void *field) {
    double v;
    switch (k->type) {
    case SCHEMA_NUMBER:
        if (schema_number(w, k, n, k->name, &v)) return w->err->code;
        *(double *)field = schema_to_stored(k, v);
        return 0;
    case SCHEMA_INT:
        if (schema_number(w, k, n, k->name, &v)) return w->err->code;
        if (v != floor(v)) return schema_fail_at(w, n, k->name, "expected a whole number, got %s", n->text);
        *(int *)field = (int)v;
        return 0;
    case SCHEMA_BOOL: return read_bool(w, k, n, (int *)field);
    case SCHEMA_VEC: return read_vec(w, k, n, (double *)field);
    case SCHEMA_ENUM: return read_enum(w, k, n, (int *)field);
    case SCHEMA_STRING:
        if (n->kind != SN_SCALAR || !n->text[0])
            return schema_fail_at(w, n, k->name, "expected a non-empty string, got %s", schema_kind_name(n));
        if (strlen(n->text) >= (size_t)k->count)
            return schema_fail_at(w, n, k->name, "string too long (at most %d bytes)", k->count - 1);
        snprintf((char *)field, (size_t)k->count, "%s", n->text);
        return 0;
    case SCHEMA_REF:
        if (n->kind != SN_SCALAR)
            return schema_fail_at(w, n, k->name, "expected a %s name, got %s", k->unit, schema_kind_name(n));
        if (!w->resolve) return schema_fail_at(w, n, k->name, "no %s names to refer to", k->unit);
        return w->resolve(w, k, n, (int *)field);
    case SCHEMA_SECTION: {
        if (n->kind != SN_MAP)
            return schema_fail_at(w, n, k->name, "expected a mapping of keys, got %s", schema_kind_name(n));
        char saved[512];
        schema_push(w, k->name, saved, sizeof saved);
        if (schema_read(w, k->sub, n, field)) return w->err->code;
        schema_pop(w, saved);
        return 0;
    }
    case SCHEMA_CUSTOM: {
        if (k->value_type == SCHEMA_CUSTOM || k->value_type == SCHEMA_SECTION) return 0;
        SchemaKey t = *k;
        t.type = k->value_type;
        return schema_read_value(w, &t, n, field);
    }
    }
    return 0;
}

static int key_allowed(const SchemaWalk *w, const SchemaKey *k) {
    if (k->flags & SCHEMA_DOC_ONLY) return 0;
    return !w->only_flag || (k->flags & w->only_flag);
}

/* every key of `map` must be in the section */
static int check_keys(SchemaWalk *w, const SchemaSection *s, const SNode *map) {
    const char *allowed[64];
    int nallowed = 0;
    for (int i = 0; i < s->nkeys && nallowed < 64; i++)
        if (key_allowed(w, &s->keys[i])) allowed[nallowed++] = s->keys[i].name;
    for (const SNode *c = map->child; c; c = c->next) {
        int ok = 0;
        for (int i = 0; i < nallowed; i++)
            if (strcmp(c->key, allowed[i]) == 0) ok = 1;
        if (ok) continue;
        const char *sug = stree_suggest(c->key, allowed, nallowed);
        char kp[600], list[800];
        child_path(w, c->key, kp, sizeof kp);
        schema_list_names(allowed, nallowed, list, sizeof list);
        if (sug)
            return elbow_fail(w->err, ELBOW_EXIT_SCENE,
                              "%s:%d:%d: %s: unknown key '%s' (did you mean '%s'?); expected one of: %s",
                              c->file, c->key_line, c->key_col, kp, c->key, sug, list);
        return elbow_fail(w->err, ELBOW_EXIT_SCENE, "%s:%d:%d: %s: unknown key '%s'; expected one of: %s",
                          c->file, c->key_line, c->key_col, kp, c->key, list);
    }
    return 0;
}

int schema_read(SchemaWalk *w, const SchemaSection *s, const SNode *map, void *obj) {
    if (map->kind != SN_MAP) return schema_fail_at(w, map, "", "expected a mapping of keys, got %s", schema_kind_name(map));
    if (check_keys(w, s, map)) return w->err->code;
    unsigned only = w->only_flag;
    for (int i = 0; i < s->nkeys; i++) {
        const SchemaKey *k = &s->keys[i];
        if (!key_allowed(w, k) || k->type == SCHEMA_CUSTOM) continue;
        SNode *n = schema_take(map, k->name);
        if (!n) {
            if (!(k->flags & SCHEMA_REQUIRED)) continue;
            if (k->type == SCHEMA_REF)
                return schema_fail_at(w, map, k->name, "missing required key (a %s name)", k->unit);
            return schema_fail_at(w, map, k->name, "missing required key: %s", k->help);
        }
        if (k->flags & SCHEMA_AUTO) {
            int is_auto = n->kind == SN_SCALAR && !n->quoted && !strcmp(n->text, "auto");
            *(int *)((char *)obj + k->set_offset) = is_auto;
            if (is_auto) continue;
        }
        w->only_flag = 0; /* the filter applies to the top level only */
        int rc = schema_read_value(w, k, n, FIELD(obj, k));
        w->only_flag = only;
        if (rc) return rc;
        if (k->flags & SCHEMA_SET_FLAG) *(int *)((char *)obj + k->set_offset) = 1;
    }
    return 0;
}
