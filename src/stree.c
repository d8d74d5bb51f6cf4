/* STree: YAML (libfyaml events) -> position-carrying tree, includes, merge, --set. */
#include "stree.h"

#include <errno.h>
#include <fcntl.h>
#include <libfyaml.h>
#include <limits.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

/* Work done by one stree_load / stree_load_string call. `nodes` counts every node made,
 * including the copies of a file included more than once, so that include fan-out (a file
 * including one file 64 times, each of those including another 64 times, ...) costs at
 * most STREE_MAX_NODES node copies however the includes are arranged. */
typedef struct {
    long long bytes;       /* bytes read so far, all files */
    long nodes;            /* nodes made so far (parsed and copied) */
    int nfiles;            /* distinct files read (entries of files) */
    struct {               /* each file is read and parsed once; later includes copy it */
        dev_t dev;
        ino_t ino;
        SNode *tree;       /* the file with its own includes merged in (NULL while loading) */
    } files[STREE_MAX_FILES];
} LoadCtx;

static char *dup_str(const char *s, size_t n) {
    char *p = malloc(n + 1);
    if (!p) return NULL;
    memcpy(p, s, n);
    p[n] = '\0';
    return p;
}

/* File names are shared by every node from one file (1,000,000 table values would
 * otherwise hold 1,000,000 copies): SNode.file points into a reference-counted block. */
typedef struct {
    size_t refs;
    char s[];
} FileName;

static FileName *fname_of(char *s) { return (FileName *)(void *)(s - offsetof(FileName, s)); }

static char *fname_new(const char *s) {
    size_t n = strlen(s);
    FileName *f = malloc(sizeof *f + n + 1);
    if (!f) return NULL;
    f->refs = 1;
    memcpy(f->s, s, n + 1);
    return f->s;
}

static char *fname_ref(char *s) {
    fname_of(s)->refs++;
    return s;
}

static void fname_unref(char *s) {
    if (s && --fname_of(s)->refs == 0) free(fname_of(s));
}

/* a node whose file is `fname` (a shared name from fname_new, which gains a reference) */
static SNode *node_new_shared(SNodeKind kind, char *fname, int line, int col) {
    SNode *n = calloc(1, sizeof *n);
    if (!n) return NULL;
    n->kind = kind;
    n->file = fname_ref(fname);
    n->line = line;
    n->col = col;
    return n;
}

static SNode *node_new(SNodeKind kind, const char *file, int line, int col) {
    char *fname = fname_new(file);
    if (!fname) return NULL;
    SNode *n = node_new_shared(kind, fname, line, col);
    fname_unref(fname);
    return n;
}

void stree_free(SNode *n) {
    while (n) {
        SNode *next = n->next;
        stree_free(n->child);
        free(n->key);
        free(n->text);
        fname_unref(n->file);
        free(n);
        n = next;
    }
}

SNode *stree_get(const SNode *map, const char *key) {
    if (!map || map->kind != SN_MAP) return NULL;
    for (SNode *c = map->child; c; c = c->next)
        if (c->key && strcmp(c->key, key) == 0) return c;
    return NULL;
}

int stree_count(const SNode *n) {
    int k = 0;
    if (n)
        for (SNode *c = n->child; c; c = c->next) k++;
    return k;
}

static SNode **last_link(SNode *parent) {
    SNode **p = &parent->child;
    while (*p) p = &(*p)->next;
    return p;
}

static void append_child(SNode *parent, SNode *child) { *last_link(parent) = child; }

/* ------------------------------------------------------------- key index (hash) --- */

/* (parent, key) -> entry: duplicate-key checks while parsing and key lookups while
 * merging in O(1), so that a mapping with 100,000 keys costs 100,000 steps, not 10^10. */
typedef struct {
    const void *parent;
    const char *key; /* NULL = empty slot */
    SNode *node;     /* merging: the child with this key; NULL = removed */
    int line, col;   /* parsing: where the key was first given */
} KeyEntry;

typedef struct {
    KeyEntry *slots;
    size_t cap, used; /* cap is a power of two */
} KeyIndex;

static size_t key_hash(const void *parent, const char *key) {
    uint64_t h = 1469598103934665603ull ^ (uint64_t)(uintptr_t)parent;
    for (const unsigned char *p = (const unsigned char *)key; *p; p++) h = (h ^ *p) * 1099511628211ull;
    return (size_t)(h ^ (h >> 29));
}

static void key_index_free(KeyIndex *ix) {
    free(ix->slots);
    memset(ix, 0, sizeof *ix);
}

/* the entry for (parent, key): the existing one, or an empty slot to fill in */
static KeyEntry *key_slot(KeyIndex *ix, const void *parent, const char *key) {
    size_t mask = ix->cap - 1;
    for (size_t i = key_hash(parent, key) & mask;; i = (i + 1) & mask) {
        KeyEntry *e = &ix->slots[i];
        if (!e->key || (e->parent == parent && strcmp(e->key, key) == 0)) return e;
    }
}

/* the entry for (parent, key), NULL if absent */
static KeyEntry *key_find(KeyIndex *ix, const void *parent, const char *key) {
    if (!ix->cap) return NULL;
    KeyEntry *e = key_slot(ix, parent, key);
    return e->key ? e : NULL;
}

/* adds (parent, key) (which must be absent); NULL when out of memory */
static KeyEntry *key_add(KeyIndex *ix, const void *parent, const char *key) {
    if (2 * (ix->used + 1) > ix->cap) {
        KeyIndex big = {calloc(ix->cap ? 2 * ix->cap : 64, sizeof(KeyEntry)), ix->cap ? 2 * ix->cap : 64, 0};
        if (!big.slots) return NULL;
        for (size_t i = 0; i < ix->cap; i++)
            if (ix->slots[i].key) {
                *key_slot(&big, ix->slots[i].parent, ix->slots[i].key) = ix->slots[i];
                big.used++;
            }
        free(ix->slots);
        *ix = big;
    }
    KeyEntry *e = key_slot(ix, parent, key);
    e->parent = parent;
    e->key = key;
    ix->used++;
    return e;
}

/* ---------------------------------------------------------------- parsing (events) --- */

typedef struct {
    SNode *node;        /* the open collection */
    SNode **tail;       /* where its next child goes (appending stays O(1)) */
    char *pending_key;  /* mapping: key waiting for its value */
    int key_line, key_col;
} Frame;

/* the state of one parse: the open collections and the keys seen (duplicate check) */
typedef struct {
    LoadCtx *ctx;
    KeyIndex keys;
} Parse;

/* counts a new node against STREE_MAX_NODES; 0 if within the limit */
static int count_node(LoadCtx *ctx, const char *name, int line, int col, ElbowError *err) {
    if (++ctx->nodes <= STREE_MAX_NODES) return 0;
    return elbow_fail(err, ELBOW_EXIT_SCENE,
                      "%s:%d:%d: the scene and its includes hold more than %ld YAML values (keys, "
                      "numbers, lists; counting a file included n times n times); split the data "
                      "or include it once",
                      name, line, col, STREE_MAX_NODES);
}

static void token_pos(struct fy_token *t, int *line, int *col) {
    const struct fy_mark *m = t ? fy_token_start_mark(t) : NULL;
    if (m) {
        *line = m->line + 1;
        *col = m->column + 1;
    }
}

/* first collected libfyaml diagnostic as "file:line:col: message" */
static void diag_message(struct fy_parser *fyp, const char *name, ElbowError *err) {
    struct fy_diag *diag = fy_parser_get_diag(fyp);
    void *iter = NULL;
    struct fy_diag_error *de = diag ? fy_diag_errors_iterate(diag, &iter) : NULL;
    if (de)
        /* fy_diag_error positions are 1-based already (fy_mark's are 0-based) */
        elbow_fail(err, ELBOW_EXIT_SCENE, "%s:%d:%d: YAML syntax error: %s", name, de->line,
                   de->column, de->msg ? de->msg : "invalid YAML");
    else
        elbow_fail(err, ELBOW_EXIT_SCENE, "%s: YAML syntax error", name);
    if (diag) fy_diag_unref(diag);
}

/* adds a finished node to the top frame; 0 on success */
static int frame_add(Parse *ps, Frame *top, SNode *n, const char *name, ElbowError *err) {
    SNode *parent = top->node;
    if (parent->kind == SN_SEQ) {
        *top->tail = n;
        top->tail = &n->next;
        return 0;
    }
    if (!top->pending_key) { /* n is a key */
        if (n->kind != SN_SCALAR) {
            elbow_fail(err, ELBOW_EXIT_SCENE, "%s:%d:%d: mapping keys must be plain names, not %s",
                       name, n->line, n->col, n->kind == SN_MAP ? "mappings" : "sequences");
            stree_free(n);
            return -1;
        }
        KeyEntry *dup = key_find(&ps->keys, parent, n->text);
        if (dup) {
            elbow_fail(err, ELBOW_EXIT_SCENE,
                       "%s:%d:%d: duplicate key '%s' (first given at line %d, column %d); each "
                       "name may appear once",
                       name, n->line, n->col, n->text, dup->line, dup->col);
            stree_free(n);
            return -1;
        }
        KeyEntry *e = key_add(&ps->keys, parent, n->text); /* n->text becomes the child's key */
        if (!e) {
            elbow_fail(err, ELBOW_EXIT_INTERNAL, "%s: out of memory", name);
            stree_free(n);
            return -1;
        }
        e->line = n->line;
        e->col = n->col;
        top->pending_key = n->text;
        top->key_line = n->line;
        top->key_col = n->col;
        n->text = NULL;
        stree_free(n);
        return 0;
    }
    n->key = top->pending_key;
    n->key_line = top->key_line;
    n->key_col = top->key_col;
    top->pending_key = NULL;
    *top->tail = n;
    top->tail = &n->next;
    return 0;
}

static SNode *parse_with(struct fy_parser *fyp, const char *name, LoadCtx *ctx, ElbowError *err) {
    Frame stack[STREE_MAX_DEPTH + 1];
    Parse ps = {ctx, {NULL, 0, 0}};
    char *fname = fname_new(name);
    if (!fname) {
        elbow_fail(err, ELBOW_EXIT_INTERNAL, "%s: out of memory", name);
        return NULL;
    }
    int depth = 0, ndocs = 0, failed = 0;
    SNode *root = NULL;
    struct fy_event *ev;
    memset(stack, 0, sizeof stack);
    while (!failed && (ev = fy_parser_parse(fyp)) != NULL) {
        int line = 1, col = 1;
        token_pos(fy_event_get_token(ev), &line, &col);
        SNode *n = NULL;
        switch (ev->type) {
        case FYET_DOCUMENT_START:
            if (++ndocs > 1) {
                elbow_fail(err, ELBOW_EXIT_SCENE,
                           "%s:%d:%d: a scene file holds one YAML document; found a second one",
                           name, line, col);
                failed = 1;
            }
            break;
        case FYET_MAPPING_START:
        case FYET_SEQUENCE_START:
            if (depth >= STREE_MAX_DEPTH) {
                elbow_fail(err, ELBOW_EXIT_SCENE, "%s:%d:%d: nesting deeper than %d levels",
                           name, line, col, STREE_MAX_DEPTH);
                failed = 1;
                break;
            }
            if (count_node(ctx, name, line, col, err)) { failed = 1; break; }
            n = node_new_shared(ev->type == FYET_MAPPING_START ? SN_MAP : SN_SEQ, fname, line, col);
            if (!n) { failed = 1; break; }
            stack[++depth].node = n;
            stack[depth].tail = &n->child;
            break;
        case FYET_MAPPING_END:
        case FYET_SEQUENCE_END: {
            if (depth < 1) { failed = 1; break; }
            SNode *done = stack[depth].node;
            free(stack[depth].pending_key);
            stack[depth].pending_key = NULL;
            depth--;
            if (depth == 0) {
                root = done;
            } else if (frame_add(&ps, &stack[depth], done, name, err)) {
                failed = 1;
            }
            break;
        }
        case FYET_SCALAR: {
            size_t len = 0;
            struct fy_token *t = ev->scalar.value;
            const char *txt = t ? fy_token_get_text(t, &len) : "";
            if (!txt) txt = "";
            if (count_node(ctx, name, line, col, err)) { failed = 1; break; }
            n = node_new_shared(SN_SCALAR, fname, line, col);
            if (!n) { failed = 1; break; }
            n->text = dup_str(txt, len);
            if (!n->text) { stree_free(n); failed = 1; break; }
            enum fy_scalar_style st = t ? fy_token_scalar_style(t) : FYSS_PLAIN;
            n->quoted = st != FYSS_PLAIN && st != FYSS_ANY;
            if (depth == 0) {
                if (root) stree_free(root);
                root = n; /* a document that is a bare scalar: rejected by the caller */
            } else if (frame_add(&ps, &stack[depth], n, name, err)) {
                failed = 1;
            }
            break;
        }
        case FYET_ALIAS:
            elbow_fail(err, ELBOW_EXIT_SCENE,
                       "%s:%d:%d: YAML aliases (*name) are not supported in scene files; use "
                       "include: and overrides instead",
                       name, line, col);
            failed = 1;
            break;
        default:
            break;
        }
        fy_parser_event_free(fyp, ev);
    }
    if (!failed && fy_parser_get_stream_error(fyp)) {
        diag_message(fyp, name, err);
        failed = 1;
    }
    key_index_free(&ps.keys);
    fname_unref(fname);
    /* unwind whatever is still open */
    for (; depth > 0; depth--) {
        free(stack[depth].pending_key);
        stree_free(stack[depth].node);
    }
    if (failed) {
        if (err && err->code == 0) elbow_fail(err, ELBOW_EXIT_SCENE, "%s: could not parse", name);
        stree_free(root);
        return NULL;
    }
    if (!root) root = node_new(SN_MAP, name, 1, 1); /* empty file = empty mapping */
    return root;
}

/* a parser whose diagnostics are collected (for our message), never printed */
static void diag_silent(struct fy_diag *diag, void *user, const char *buf, size_t len) {
    (void)diag; (void)user; (void)buf; (void)len;
}

static struct fy_parser *parser_new(int json) {
    struct fy_diag_cfg dcfg;
    fy_diag_cfg_default(&dcfg);
    dcfg.fp = NULL;
    dcfg.output_fn = diag_silent;
    dcfg.colorize = false;
    struct fy_diag *diag = fy_diag_create(&dcfg);
    if (diag) fy_diag_set_collect_errors(diag, true);
    struct fy_parse_cfg cfg;
    memset(&cfg, 0, sizeof cfg);
    cfg.flags = FYPCF_QUIET | FYPCF_COLLECT_DIAG | (json ? FYPCF_JSON_FORCE : 0);
    cfg.diag = diag;
    struct fy_parser *p = fy_parser_create(&cfg);
    if (diag) fy_diag_unref(diag); /* the parser holds its own reference */
    return p;
}

/* destroys the parser and its diag. fy_parser_destroy() only drops its reference with
 * fy_diag_unref(), which in libfyaml 0.7.12 frees the diag but not the errors it collected
 * (only fy_diag_destroy() frees those): every YAML syntax error leaked ~500 bytes. */
static void parser_free(struct fy_parser *fyp) {
    struct fy_diag *diag = fy_parser_get_diag(fyp); /* our reference outlives the parser's */
    fy_parser_destroy(fyp);
    if (diag) fy_diag_destroy(diag);
}

/* YAML text must be Unicode, and libfyaml only reads UTF-8; worse, libfyaml 0.7.12 loops
 * forever on a directive whose name holds an invalid UTF-8 byte ("%\xff", found by
 * tests/fuzz/fuzz_scene). So invalid UTF-8 is rejected before libfyaml sees the text. */
static int check_utf8(const char *name, const char *text, size_t len, ElbowError *err) {
    const unsigned char *s = (const unsigned char *)text;
    int line = 1, col = 1;
    for (size_t i = 0; i < len;) {
        unsigned c = s[i];
        size_t n = c < 0x80 ? 1 : c >= 0xc2 && c <= 0xdf ? 2 : c >= 0xe0 && c <= 0xef ? 3 : c >= 0xf0 && c <= 0xf4 ? 4 : 0;
        int ok = n > 0 && n <= len - i;
        for (size_t k = 1; ok && k < n; k++) ok = (s[i + k] & 0xc0) == 0x80;
        if (ok && n >= 3) { /* overlong forms, surrogates, beyond U+10FFFF */
            unsigned d = s[i + 1];
            ok = !((c == 0xe0 && d < 0xa0) || (c == 0xed && d >= 0xa0) || (c == 0xf0 && d < 0x90) ||
                   (c == 0xf4 && d >= 0x90));
        }
        if (!ok)
            return elbow_fail(err, ELBOW_EXIT_SCENE, "%s:%d:%d: not UTF-8 text (byte 0x%02x); scene files are UTF-8",
                              name, line, col, c);
        if (c == 0) /* YAML forbids it; libfyaml would stop reading there without a word */
            return elbow_fail(err, ELBOW_EXIT_SCENE, "%s:%d:%d: NUL byte (0x00) in the text; scene files are UTF-8 text",
                              name, line, col);
        if (c == '\n') {
            line++;
            col = 1;
        } else {
            col++;
        }
        i += n;
    }
    return 0;
}

static SNode *parse_text_as(const char *name, const char *text, size_t len, LoadCtx *ctx, int json, ElbowError *err) {
    if (check_utf8(name, text, len, err)) return NULL;
    struct fy_parser *fyp = parser_new(json);
    if (!fyp) {
        elbow_fail(err, ELBOW_EXIT_INTERNAL, "%s: cannot create YAML parser", name);
        return NULL;
    }
    SNode *root = NULL;
    if (fy_parser_set_string(fyp, text, len) == 0) root = parse_with(fyp, name, ctx, err);
    else elbow_fail(err, ELBOW_EXIT_SCENE, "%s: cannot read input", name);
    parser_free(fyp);
    return root;
}

static SNode *parse_text(const char *name, const char *text, size_t len, LoadCtx *ctx, ElbowError *err) {
    return parse_text_as(name, text, len, ctx, 0, err);
}

SNode *stree_load_string(const char *name, const char *text, size_t len, ElbowError *err) {
    LoadCtx ctx;
    memset(&ctx, 0, sizeof ctx);
    if (len > (size_t)STREE_MAX_BYTES) {
        elbow_fail(err, ELBOW_EXIT_SCENE, "%s: %zu bytes of YAML; scenes are limited to %ld MiB", name, len,
                   STREE_MAX_BYTES >> 20);
        return NULL;
    }
    return parse_text(name, text, len, &ctx, err);
}

/* "a FIFO", "a directory", ... for messages about files that are not regular files */
static const char *file_kind(mode_t mode) {
    if (S_ISDIR(mode)) return "a directory";
    if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISSOCK(mode)) return "a socket";
    return "not a regular file";
}

/* Reads the whole of one regular file (so that check_utf8 sees all of it), counting its
 * bytes against STREE_MAX_BYTES. The file is opened with O_NONBLOCK, so that opening a
 * FIFO never waits for a writer, and refused unless fstat says it is a regular file.
 * `from` (the include: entry naming it, or NULL for the top file) labels messages. */
static char *read_scene_file(const char *path, const SNode *from, LoadCtx *ctx, size_t *len_out,
                             struct stat *st, ElbowError *err) {
    char where[PATH_MAX + 64] = "";
    if (from) snprintf(where, sizeof where, "%s:%d:%d: include: ", from->file, from->line, from->col);
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) {
        elbow_fail(err, ELBOW_EXIT_SCENE, "%s%s: cannot open scene file: %s", where, path, strerror(errno));
        return NULL;
    }
    if (fstat(fd, st) != 0) {
        elbow_fail(err, ELBOW_EXIT_SCENE, "%s%s: cannot read scene file: %s", where, path, strerror(errno));
        close(fd);
        return NULL;
    }
    if (!S_ISREG(st->st_mode)) {
        elbow_fail(err, ELBOW_EXIT_SCENE, "%s%s: is %s; scene files must be regular files", where, path,
                   file_kind(st->st_mode));
        close(fd);
        return NULL;
    }
    long long room = STREE_MAX_BYTES - ctx->bytes;
    if ((long long)st->st_size > room) {
        elbow_fail(err, ELBOW_EXIT_SCENE,
                   "%s%s: %lld bytes; a scene and its includes are limited to %ld MiB together", where, path,
                   (long long)st->st_size, STREE_MAX_BYTES >> 20);
        close(fd);
        return NULL;
    }
    /* read up to the limit + 1 byte: a file that grew since fstat is still caught */
    size_t cap = (size_t)st->st_size + 1, len = 0;
    char *buf = malloc(cap);
    int bad = !buf;
    while (!bad) {
        if (len == cap) {
            if ((long long)len > room) break;
            size_t ncap = 2 * cap;
            if ((long long)ncap > room + 1) ncap = (size_t)room + 1;
            char *nb = realloc(buf, ncap);
            if (!nb) {
                bad = 1;
                break;
            }
            buf = nb;
            cap = ncap;
        }
        ssize_t r = read(fd, buf + len, cap - len);
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) bad = 1;
        if (r <= 0) break;
        len += (size_t)r;
    }
    close(fd);
    if (bad) {
        free(buf);
        elbow_fail(err, ELBOW_EXIT_SCENE, "%s%s: cannot read scene file: %s", where, path, strerror(errno));
        return NULL;
    }
    if ((long long)len > room) {
        free(buf);
        elbow_fail(err, ELBOW_EXIT_SCENE, "%s%s: a scene and its includes are limited to %ld MiB together",
                   where, path, STREE_MAX_BYTES >> 20);
        return NULL;
    }
    ctx->bytes += (long long)len;
    *len_out = len;
    return buf;
}

/* ----------------------------------------------------------------------- merging --- */

static int is_null(const SNode *n) {
    return n->kind == SN_SCALAR && !n->quoted && (!strcmp(n->text, "null") || !strcmp(n->text, "~"));
}

/* removes child c from map (and frees it) */
static void remove_child(SNode *map, SNode *c) {
    for (SNode **p = &map->child; *p; p = &(*p)->next) {
        if (*p == c) {
            *p = c->next;
            c->next = NULL;
            stree_free(c);
            return;
        }
    }
}

/* Deep merge in O(n) for n keys: dst's keys are indexed once (a hash), src's appended at a
 * remembered tail, and keys that an override of null removes are only marked while merging
 * and unlinked in one pass at the end. */
void stree_merge(SNode *dst, SNode *src) {
    if (!dst || !src) return;
    if (dst->kind != SN_MAP || src->kind != SN_MAP) {
        /* replace dst's content by src's, keeping dst's key */
        stree_free(dst->child);
        free(dst->text);
        fname_unref(dst->file);
        dst->kind = src->kind;
        dst->text = src->text;
        dst->quoted = src->quoted;
        dst->file = src->file;
        dst->line = src->line;
        dst->col = src->col;
        dst->child = src->child;
        src->text = NULL;
        src->file = NULL;
        src->child = NULL;
        stree_free(src);
        return;
    }
    KeyIndex ix = {NULL, 0, 0};
    int indexed = 1, removed = 0;
    SNode **tail = &dst->child;
    for (SNode *d = dst->child; d; d = d->next) {
        if (indexed && d->key) {
            KeyEntry *e = key_add(&ix, dst, d->key);
            if (e) e->node = d;
            else indexed = 0; /* out of memory: fall back to linear lookups */
        }
        tail = &d->next;
    }
    SNode *c = src->child;
    src->child = NULL;
    while (c) {
        SNode *next = c->next;
        c->next = NULL;
        SNode *d = NULL;
        KeyEntry *e = NULL;
        if (indexed) {
            e = key_find(&ix, dst, c->key);
            d = e ? e->node : NULL;
        } else {
            d = stree_get(dst, c->key);
            if (d && d->used == -1) d = NULL;
        }
        if (is_null(c)) {
            /* an override of null removes the key (e.g. explicit mass -> density) */
            if (d) {
                d->used = -1; /* unlinked below */
                removed = 1;
                if (e) e->node = NULL;
            }
            stree_free(c);
        } else if (d) {
            d->key_line = c->key_line;
            d->key_col = c->key_col;
            stree_merge(d, c);
        } else {
            *tail = c;
            tail = &c->next;
            if (indexed) {
                if (e) e->node = c; /* a key removed earlier in this merge, given again */
                else if ((e = key_add(&ix, dst, c->key)) != NULL) e->node = c;
                else indexed = 0;
            }
        }
        c = next;
    }
    key_index_free(&ix);
    if (removed) {
        for (SNode **p = &dst->child; *p;) {
            SNode *d = *p;
            if (d->used == -1) {
                *p = d->next;
                d->next = NULL;
                stree_free(d);
            } else {
                p = &d->next;
            }
        }
    }
    stree_free(src);
}

/* a deep copy of n (and of its siblings when `siblings`), counted against STREE_MAX_NODES */
static SNode *copy_tree(const SNode *n, int siblings, LoadCtx *ctx, ElbowError *err) {
    SNode *head = NULL, **tail = &head;
    for (; n; n = siblings ? n->next : NULL) {
        if (count_node(ctx, n->file, n->line, n->col, err)) break;
        SNode *c = node_new_shared(n->kind, n->file, n->line, n->col);
        if (!c) {
            elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
            break;
        }
        *tail = c;
        tail = &c->next;
        c->key_line = n->key_line;
        c->key_col = n->key_col;
        c->quoted = n->quoted;
        if ((n->key && !(c->key = dup_str(n->key, strlen(n->key)))) ||
            (n->text && !(c->text = dup_str(n->text, strlen(n->text))))) {
            elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
            break;
        }
        if (n->child && !(c->child = copy_tree(n->child, 1, ctx, err))) break;
        if (!siblings) return head;
    }
    if (err && err->code) {
        stree_free(head);
        return NULL;
    }
    return head;
}

SNode *stree_copy(const SNode *n, ElbowError *err) {
    LoadCtx *ctx = calloc(1, sizeof *ctx); /* only its node count is used */
    if (!ctx) {
        elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
        return NULL;
    }
    SNode *c = copy_tree(n, 0, ctx, err);
    free(ctx);
    return c;
}

/* ---------------------------------------------------------------------- includes --- */

void stree_dir_of(const char *path, char *out, size_t n) {
    const char *slash = strrchr(path, '/');
    if (!slash) snprintf(out, n, ".");
    else snprintf(out, n, "%.*s", (int)(slash - path), path);
}

typedef struct {
    LoadCtx ctx;
    char chain[STREE_MAX_INCLUDE_DEPTH + 1][PATH_MAX]; /* real paths of the files being loaded */
} Loader;

static SNode *load_rec(Loader *ld, const char *path, int depth, ElbowError *err, const SNode *from);

/* loads the files named by `inc` (a string or list of strings) and merges them into acc */
static int load_includes(Loader *ld, const SNode *inc, const char *including, SNode *acc, int depth,
                         ElbowError *err) {
    const SNode *items[STREE_MAX_INCLUDES];
    int n = 0;
    if (inc->kind == SN_SCALAR) {
        items[n++] = inc;
    } else if (inc->kind == SN_SEQ) {
        int total = stree_count(inc);
        if (total > STREE_MAX_INCLUDES)
            return elbow_fail(err, ELBOW_EXIT_SCENE,
                              "%s:%d:%d: include: %d files listed; at most %d per include: list (include "
                              "a file that includes the rest)",
                              inc->file, inc->line, inc->col, total, STREE_MAX_INCLUDES);
        for (const SNode *c = inc->child; c; c = c->next) items[n++] = c;
    }
    if (n == 0 || inc->kind == SN_MAP) {
        return elbow_fail(err, ELBOW_EXIT_SCENE,
                          "%s:%d:%d: include: expected a file name or a list of file names",
                          inc->file, inc->line, inc->col);
    }
    for (int i = 0; i < n; i++) {
        if (items[i]->kind != SN_SCALAR || !items[i]->text[0])
            return elbow_fail(err, ELBOW_EXIT_SCENE,
                              "%s:%d:%d: include: expected a file name (a string)",
                              items[i]->file, items[i]->line, items[i]->col);
        char dir[PATH_MAX], full[PATH_MAX * 2];
        stree_dir_of(including, dir, sizeof dir);
        if (items[i]->text[0] == '/') snprintf(full, sizeof full, "%s", items[i]->text);
        else snprintf(full, sizeof full, "%s/%s", dir, items[i]->text);
        SNode *sub = load_rec(ld, full, depth + 1, err, items[i]);
        if (!sub) return err->code ? err->code : ELBOW_EXIT_SCENE;
        stree_merge(acc, sub);
    }
    return 0;
}

/* the file (with its includes merged in), read and parsed at its first include only; any
 * later include of the same file (same device and inode) gets a copy of that tree */
static SNode *load_rec(Loader *ld, const char *path, int depth, ElbowError *err, const SNode *from) {
    LoadCtx *ctx = &ld->ctx;
    char real[PATH_MAX];
    if (!realpath(path, real)) {
        /* the reason: /dev/stdin on a pipe resolves to "pipe:[...]", which is no path, yet
         * the name opens; say what it is rather than "no such file" */
        int e = errno;
        struct stat st;
        char why[128];
        if (stat(path, &st) == 0 && !S_ISREG(st.st_mode))
            snprintf(why, sizeof why, "it is %s; scene files must be regular files", file_kind(st.st_mode));
        else if (e == ENOENT)
            snprintf(why, sizeof why, "no such file");
        else
            snprintf(why, sizeof why, "%s", strerror(e));
        if (from)
            elbow_fail(err, ELBOW_EXIT_SCENE, "%s:%d:%d: include: cannot open '%s' (%s)",
                       from->file, from->line, from->col, path, why);
        else
            elbow_fail(err, ELBOW_EXIT_SCENE, "%s: cannot open scene file (%s)", path, why);
        return NULL;
    }
    if (depth >= STREE_MAX_INCLUDE_DEPTH) {
        elbow_fail(err, ELBOW_EXIT_SCENE, "%s:%d:%d: include: nested more than %d deep",
                   from->file, from->line, from->col, STREE_MAX_INCLUDE_DEPTH);
        return NULL;
    }
    for (int i = 0; i < depth; i++) {
        if (strcmp(ld->chain[i], real) == 0) {
            elbow_fail(err, ELBOW_EXIT_SCENE,
                       "%s:%d:%d: include: circular include of '%s' (it includes itself through "
                       "this chain)",
                       from->file, from->line, from->col, path);
            return NULL;
        }
    }
    snprintf(ld->chain[depth], PATH_MAX, "%s", real);
    /* already loaded? (stat, not open: a cached file is never opened again) */
    struct stat st;
    if (stat(path, &st) == 0)
        for (int i = 0; i < ctx->nfiles; i++)
            if (ctx->files[i].dev == st.st_dev && ctx->files[i].ino == st.st_ino && ctx->files[i].tree)
                return copy_tree(ctx->files[i].tree, 0, ctx, err);
    if (ctx->nfiles >= STREE_MAX_FILES) {
        elbow_fail(err, ELBOW_EXIT_SCENE, "%s:%d:%d: include: more than %d different files in one scene",
                   from->file, from->line, from->col, STREE_MAX_FILES);
        return NULL;
    }
    size_t len = 0;
    char *text = read_scene_file(path, from, ctx, &len, &st, err);
    if (!text) return NULL;
    SNode *root = parse_text(path, text, len, ctx, err);
    free(text);
    if (!root) return NULL;
    if (root->kind != SN_MAP) {
        elbow_fail(err, ELBOW_EXIT_SCENE, "%s:%d:%d: a scene file must be a mapping of keys",
                   path, root->line, root->col);
        stree_free(root);
        return NULL;
    }
    /* detach include: and merge this file over what it includes */
    SNode *inc = NULL, **pp = &root->child;
    while (*pp) {
        if (strcmp((*pp)->key, "include") == 0) {
            inc = *pp;
            *pp = inc->next;
            inc->next = NULL;
            break;
        }
        pp = &(*pp)->next;
    }
    SNode *acc = root;
    if (inc) {
        acc = node_new(SN_MAP, path, 1, 1);
        if (!acc || load_includes(ld, inc, path, acc, depth, err)) {
            stree_free(inc);
            stree_free(acc);
            stree_free(root);
            return NULL;
        }
        stree_free(inc);
        stree_merge(acc, root);
    }
    /* remember it for later includes of the same file (the caller merges acc away) */
    int slot = ctx->nfiles++;
    ctx->files[slot].dev = st.st_dev;
    ctx->files[slot].ino = st.st_ino;
    ctx->files[slot].tree = depth > 0 ? copy_tree(acc, 0, ctx, err) : NULL;
    if (depth > 0 && !ctx->files[slot].tree) {
        stree_free(acc);
        return NULL;
    }
    return acc;
}

SNode *stree_load(const char *path, ElbowError *err) {
    Loader *ld = calloc(1, sizeof *ld);
    if (!ld) {
        elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
        return NULL;
    }
    SNode *root = load_rec(ld, path, 0, err, NULL);
    for (int i = 0; i < ld->ctx.nfiles; i++) stree_free(ld->ctx.files[i].tree);
    free(ld);
    return root;
}

SNode *stree_load_json(const char *path, ElbowError *err) {
    LoadCtx *ctx = calloc(1, sizeof *ctx);
    if (!ctx) {
        elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
        return NULL;
    }
    size_t len = 0;
    struct stat st;
    SNode *root = NULL;
    char *text = read_scene_file(path, NULL, ctx, &len, &st, err);
    if (text) root = parse_text_as(path, text, len, ctx, 1, err);
    free(text);
    free(ctx);
    return root;
}

/* ------------------------------------------------------------------------- --set --- */

int stree_set(SNode *root, const char *assignment, ElbowError *err) {
    const char *eq = strchr(assignment, '=');
    char label[512];
    snprintf(label, sizeof label, "--set %s", assignment);
    if (!eq || eq == assignment)
        return elbow_fail(err, ELBOW_EXIT_USAGE,
                          "--set %s: %sexpected key.path=value, e.g. --set experiment.duration=2",
                          assignment, eq ? "no key before '='; " : "");
    /* every key of the dotted path must be non-empty: "a..b", "a." and ".a" are mistakes,
     * not a silent no-op (the walk below would skip an empty last key) */
    for (const char *p = assignment, *seg = assignment;; p++) {
        if (p != eq && *p != '.') continue;
        if (p == seg)
            return elbow_fail(err, ELBOW_EXIT_USAGE,
                              "--set %s: empty key at column %d of '%.*s'; keys are separated by single "
                              "dots, e.g. --set experiment.duration=2",
                              assignment, (int)(p - assignment) + 1, (int)(eq - assignment), assignment);
        if (p == eq) break;
        seg = p + 1;
    }
    const char *value = eq + 1;
    int value_col = (int)(value - assignment) + 7; /* after "--set " */
    SNode *val = stree_load_string(label, value, strlen(value), err);
    if (!val) return err->code;
    if (!*value) { /* empty value: an empty string, not a mapping */
        val->kind = SN_SCALAR;
        val->text = dup_str("", 0);
    }
    /* positions inside the one-line value are relative to the value */
    val->line = 1;
    val->col = value_col;
    /* walk/create the dotted path */
    SNode *cur = root;
    const char *p = assignment;
    while (p < eq) {
        const char *dot = memchr(p, '.', (size_t)(eq - p));
        const char *end = dot ? dot : eq;
        if (end == p) {
            stree_free(val);
            return elbow_fail(err, ELBOW_EXIT_USAGE, "--set %s: empty key in the path", assignment);
        }
        char *key = dup_str(p, (size_t)(end - p));
        if (cur->kind != SN_MAP) {
            elbow_fail(err, ELBOW_EXIT_SCENE,
                       "--set %s: '%s' is inside %s:%d:%d, which is not a mapping", assignment,
                       key, cur->file, cur->line, cur->col);
            free(key);
            stree_free(val);
            return err->code;
        }
        SNode *next = stree_get(cur, key);
        if (!dot) {
            val->key = key;
            val->key_line = 1;
            val->key_col = (int)(p - assignment) + 7;
            if (is_null(val)) { /* remove the key (nothing to do if it is absent) */
                if (next) remove_child(cur, next);
                stree_free(val);
            } else if (next) {
                stree_merge(next, val);
            } else {
                append_child(cur, val);
            }
            return 0;
        }
        if (!next) {
            next = node_new(SN_MAP, label, 1, (int)(p - assignment) + 7);
            if (!next) {
                free(key);
                stree_free(val);
                return elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
            }
            next->key = key;
            next->key_line = 1;
            next->key_col = next->col;
            append_child(cur, next);
        } else {
            free(key);
        }
        cur = next;
        p = dot + 1;
    }
    stree_free(val);
    return 0;
}

/* ----------------------------------------------------------------- suggestions --- */

int stree_edit_distance(const char *a, const char *b) {
    size_t la = strlen(a), lb = strlen(b);
    if (la > 63 || lb > 63) return 99;
    int row[64];
    for (size_t j = 0; j <= lb; j++) row[j] = (int)j;
    for (size_t i = 1; i <= la; i++) {
        int prev = row[0];
        row[0] = (int)i;
        for (size_t j = 1; j <= lb; j++) {
            int cur = row[j];
            int cost = a[i - 1] == b[j - 1] ? 0 : 1;
            int best = prev + cost;
            if (row[j] + 1 < best) best = row[j] + 1;
            if (row[j - 1] + 1 < best) best = row[j - 1] + 1;
            row[j] = best;
            prev = cur;
        }
    }
    return row[lb];
}

const char *stree_suggest(const char *word, const char *const *candidates, int n) {
    const char *best = NULL;
    int bestd = 99;
    int limit = (int)strlen(word) / 3 + 1;
    if (limit > 3) limit = 3;
    for (int i = 0; i < n; i++) {
        int d = stree_edit_distance(word, candidates[i]);
        if (d < bestd) {
            bestd = d;
            best = candidates[i];
        }
    }
    /* also accept a candidate that contains the word or vice versa (e.g. "flex" -> "flexion_deg") */
    if (bestd > limit) {
        for (int i = 0; i < n; i++)
            if (strlen(word) >= 3 && (strstr(candidates[i], word) || strstr(word, candidates[i])))
                return candidates[i];
        return NULL;
    }
    return best;
}
