/* STree: a small YAML document tree that remembers where every node came from.
 *
 * libfyaml parses each file; we copy its events into this tree so that scene files can
 * include and override one another (deep merge of mappings) and take `--set key=value`
 * overrides, while every value still knows its file:line:col for error messages. */
#ifndef ELBOW_STREE_H
#define ELBOW_STREE_H

#include "errors.h"

/* Limits of one scene load (the file, its includes, and for stree_load_string one text).
 * Exceeding any of them is an error naming the file (and line:col), never a truncation. */
#define STREE_MAX_DEPTH 64            /* nesting of mappings and lists */
#define STREE_MAX_INCLUDE_DEPTH 16    /* include: chains */
#define STREE_MAX_INCLUDES 64         /* entries of one include: list */
#define STREE_MAX_FILES 256           /* distinct files of one scene */
#define STREE_MAX_BYTES (64L << 20)   /* bytes of all files of one scene together */
#define STREE_MAX_NODES 4000000L      /* YAML nodes made, counting every copy of a file
                                         included more than once (200,000 table rows of
                                         [t, fx, fy, fz] are 1,000,000 nodes) */

typedef enum { SN_SCALAR = 0, SN_SEQ, SN_MAP } SNodeKind;

typedef struct SNode {
    SNodeKind kind;
    char *key;             /* key text when this node is a mapping value, else NULL */
    int key_line, key_col; /* position of the key (1-based) */
    char *text;            /* scalar text (SN_SCALAR) */
    int quoted;            /* scalar was single/double quoted or a block literal */
    char *file;            /* file (or "--set ...") the node came from; owned */
    int line, col;         /* position of the value (1-based) */
    int used;              /* set when the schema walk consumed this node */
    struct SNode *child;   /* first child (SN_SEQ / SN_MAP) */
    struct SNode *next;    /* next sibling */
} SNode;

/* loads a YAML file and its `include:` files (paths relative to the including file),
 * merged in order with the including file winning. NULL on error (code ELBOW_EXIT_SCENE).
 * Only regular files are read (a FIFO, device or directory is refused without blocking);
 * each file is read and parsed once per call, however often it is included; text must be
 * UTF-8 without NUL bytes; the STREE_MAX_* limits above apply. */
SNode *stree_load(const char *path, ElbowError *err);
/* loads one JSON file (libfyaml in JSON mode; no include:, no merging), the same limits
 * and positions as stree_load; NULL on error (code ELBOW_EXIT_SCENE) */
SNode *stree_load_json(const char *path, ElbowError *err);
/* parses YAML text (for tests and fuzzing); `name` labels positions */
SNode *stree_load_string(const char *name, const char *text, size_t len, ElbowError *err);
/* applies a `dotted.key.path=value` override; the value is parsed as YAML */
int stree_set(SNode *root, const char *assignment, ElbowError *err);
/* deep merge: mappings merge key by key, anything else in `src` replaces; consumes src */
void stree_merge(SNode *dst, SNode *src);
void stree_free(SNode *n);
/* a deep copy of n (not of its siblings), positions kept; NULL on error */
SNode *stree_copy(const SNode *n, ElbowError *err);

/* child of a mapping by key (NULL if absent); does not mark it used */
SNode *stree_get(const SNode *map, const char *key);
int stree_count(const SNode *n);

/* the folder part of a path ("." when there is none) */
void stree_dir_of(const char *path, char *out, size_t n);

/* Levenshtein distance, for did-you-mean suggestions */
int stree_edit_distance(const char *a, const char *b);
/* best candidate within a plausible distance of `word`, or NULL */
const char *stree_suggest(const char *word, const char *const *candidates, int ncandidates);

#endif
