/* libFuzzer harness: scene YAML text -> stree_load_string -> scene_from_tree -> model_free.
 *
 * Input: the bytes of a scene file (no NUL terminator: the parser must respect the length).
 * Lines at the very start of the form `#set key.path=value` (YAML comments, so the YAML
 * itself parses the same) are also applied with stree_set() before scene_from_tree(), the
 * path of `elbowsim --set`.
 *
 * Oracles, besides ASan/UBSan/LeakSanitizer:
 *  - a failure returns an ELBOW_EXIT_* code equal to err.code with a non-empty message;
 *  - an accepted scene is written with scene_write_resolved() and that text must be accepted
 *    again (the resolved scene is documented to read back to the same model), with the same
 *    body/muscle/neuron/load/stimulus counts.
 * Meshes are never loaded (no model_finalize): scene_from_tree only checks that a named mesh
 * file can be opened. Positions are labelled with a path inside scenes/ so the shipped
 * relative names ("../meshes/humerus.obj") resolve.
 *
 * The same code runs in the normal build through tests/fuzz/replay.c, which includes this
 * file with ELBOW_FUZZ_REPLAY defined (no libFuzzer entry point then). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "errors.h"
#include "fuzz_lsan.h"
#include "model.h"
#include "scene.h"
#include "stree.h"

#ifndef ELBOW_SOURCE_DIR
#define ELBOW_SOURCE_DIR "."
#endif
#define FUZZ_SCENE_NAME ELBOW_SOURCE_DIR "/scenes/fuzz_input.yaml"
#define FUZZ_SCENE_MAX_SETS 8

static void fuzz_scene_die(const char *what, const ElbowError *err) {
    fprintf(stderr, "fuzz_scene: oracle failed: %s (code %d, message \"%s\")\n", what, err->code, err->msg);
    abort();
}

static void fuzz_scene_check_error(int rc, const ElbowError *err) {
    if (rc == 0) return;
#ifdef ELBOW_FUZZ_REPLAY
    if (getenv("FUZZ_VERBOSE")) fprintf(stderr, "    rejected (%d): %s\n", rc, err->msg);
#endif
    if (err->code != rc) fuzz_scene_die("returned code differs from err.code", err);
    if (!(rc == ELBOW_EXIT_SCENE || rc == ELBOW_EXIT_MESH || rc == ELBOW_EXIT_USAGE || rc == ELBOW_EXIT_GEOMETRY))
        fuzz_scene_die("unexpected exit code for bad scene input", err);
    if (!err->msg[0]) fuzz_scene_die("error without a message", err);
}

/* collects leading "#set k=v" lines (at most FUZZ_SCENE_MAX_SETS, each NUL-terminated copy) */
static int fuzz_scene_sets(const uint8_t *data, size_t size, char **sets) {
    int n = 0;
    size_t pos = 0;
    while (n < FUZZ_SCENE_MAX_SETS && size - pos > 5 && memcmp(data + pos, "#set ", 5) == 0) {
        size_t s = pos + 5, e = s;
        while (e < size && data[e] != '\n') e++;
        size_t len = e - s;
        if (memchr(data + s, '\0', len)) break; /* a command-line argument has no NUL */
        sets[n] = malloc(len + 1);
        if (!sets[n]) break;
        memcpy(sets[n], data + s, len);
        sets[n][len] = '\0';
        n++;
        pos = e < size ? e + 1 : e;
    }
    return n;
}

/* writes m as a resolved scene and reads it back; aborts if the writer's output is rejected */
static void fuzz_scene_roundtrip(const ElbowModel *m) {
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) return;
    int wrc = scene_write_resolved(m, f);
    fclose(f);
    if (wrc) {
        free(buf);
        return;
    }
    ElbowError err = {0, ""};
    SNode *root = stree_load_string(FUZZ_SCENE_NAME, buf, len, &err);
    ElbowModel *m2 = calloc(1, sizeof *m2);
    if (!m2) {
        stree_free(root);
        free(buf);
        return;
    }
    model_init(m2);
    int rc = root ? scene_from_tree(root, FUZZ_SCENE_NAME, m2, &err) : (err.code ? err.code : 1);
    if (rc) {
        fprintf(stderr, "fuzz_scene: resolved scene:\n%s\n", buf);
        fuzz_scene_die("the resolved scene of an accepted scene is rejected", &err);
    }
    if (m2->nbodies != m->nbodies || m2->nmuscles != m->nmuscles || m2->nneurons != m->nneurons ||
        m2->nloads != m->nloads || m2->nstimuli != m->nstimuli) {
        fprintf(stderr, "fuzz_scene: resolved scene:\n%s\n", buf);
        fuzz_scene_die("the resolved scene reads back with other counts", &err);
    }
    model_free(m2);
    free(m2);
    stree_free(root);
    free(buf);
}

/* one input; returns the scene_from_tree code (0 = accepted) */
static int fuzz_scene_one(const uint8_t *data, size_t size) {
    ElbowError err = {0, ""};
    SNode *root = stree_load_string(FUZZ_SCENE_NAME, (const char *)data, size, &err);
    if (!root) {
        if (!err.code) fuzz_scene_die("stree_load_string failed without an error", &err);
        fuzz_scene_check_error(err.code, &err);
        return err.code;
    }
    char *sets[FUZZ_SCENE_MAX_SETS];
    int nsets = fuzz_scene_sets(data, size, sets);
    int rc = 0;
    for (int i = 0; i < nsets && !rc; i++) rc = stree_set(root, sets[i], &err);
    for (int i = 0; i < nsets; i++) free(sets[i]);
    fuzz_scene_check_error(rc, &err);
    if (rc) {
        stree_free(root);
        return rc;
    }
    ElbowModel *m = calloc(1, sizeof *m); /* ~100 kB: not on the stack */
    if (!m) {
        stree_free(root);
        return 0;
    }
    model_init(m);
    rc = scene_from_tree(root, FUZZ_SCENE_NAME, m, &err);
    stree_free(root);
    fuzz_scene_check_error(rc, &err);
    if (rc == 0) fuzz_scene_roundtrip(m);
    model_free(m);
    free(m);
    return rc;
}

#ifndef ELBOW_FUZZ_REPLAY
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    fuzz_scene_one(data, size);
    return 0;
}
#endif
