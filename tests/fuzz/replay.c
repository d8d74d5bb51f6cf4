/* Replays the fuzz corpora and the saved crash inputs through the harness code paths, in the
 * normal build (a CTest test; under ELBOW_SANITIZE it runs with ASan + UBSan too).
 *
 *   fuzz_replay [dir-or-file]...
 *   fuzz_replay --log FILE [FIRST [LAST]]   (records of a fuzz_mesh_header_log input log)
 *
 * With no arguments (run from the source root): tests/fuzz/corpus_scene and the regressions'
 * scene-* files through fuzz_scene_one(), tests/fuzz/corpus_mesh and the regressions' mesh-*
 * files through fuzz_mesh_one(), tests/fuzz/corpus_mesh_header and the regressions' header-*
 * files through fuzz_mesh_header_one(), tests/fuzz/corpus_output and the regressions' output-*
 * files through fuzz_output_one(). Named files (or the files of named directories) go through
 * the output path if their name starts with "output" or their directory's name contains
 * "output", through fuzz_mesh_header_one() if the name contains "header", the mesh path if it
 * starts with "mesh" or its directory's name contains "mesh", else through the scene path. A
 * crash, sanitizer report or oracle abort fails the test;
 * rejected inputs are expected. FUZZ_VERBOSE=1 prints why each input was rejected. */
#define ELBOW_FUZZ_REPLAY 1
#include "fuzz_mesh_header.c" /* includes fuzz_mesh.c */
#include "fuzz_scene.c"
#include "fuzz_output.c"

#include <dirent.h>
#include <sys/stat.h>

typedef int (*OneFn)(const uint8_t *, size_t);

static int read_all(const char *path, uint8_t **out, size_t *len) {
    FILE *f = fopen(path, "rb");
    if (!f) return -1;
    size_t cap = 4096, n = 0;
    uint8_t *buf = malloc(cap);
    size_t r;
    while (buf && (r = fread(buf + n, 1, cap - n, f)) > 0) {
        n += r;
        if (n == cap) {
            uint8_t *nb = realloc(buf, cap *= 2);
            if (!nb) {
                free(buf);
                buf = NULL;
            }
            buf = nb;
        }
    }
    fclose(f);
    if (!buf) return -1;
    /* exactly-sized copy so that ASan catches reads past the input as libFuzzer would */
    uint8_t *exact = malloc(n ? n : 1);
    if (!exact) {
        free(buf);
        return -1;
    }
    memcpy(exact, buf, n);
    free(buf);
    *out = exact;
    *len = n;
    return 0;
}

/* the output path for "output*" files and for files in a directory named "*output*" */
static int is_output_input(const char *path) {
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    if (strncmp(base, "output", 6) == 0) return 1;
    if (!slash) return 0;
    const char *dir = path;
    for (const char *p = path; p < slash; p++)
        if (*p == '/') dir = p + 1;
    for (const char *p = dir; p + 6 <= slash; p++)
        if (strncmp(p, "output", 6) == 0) return 1;
    return 0;
}

/* the mesh path for "mesh*" files and for files in a directory named "*mesh*" */
static int is_mesh_input(const char *path) {
    const char *slash = strrchr(path, '/');
    const char *base = slash ? slash + 1 : path;
    if (strncmp(base, "mesh", 4) == 0) return 1;
    if (!slash) return 0;
    const char *dir = path;
    for (const char *p = path; p < slash; p++)
        if (*p == '/') dir = p + 1;
    for (const char *p = dir; p + 4 <= slash; p++)
        if (strncmp(p, "mesh", 4) == 0) return 1;
    return 0;
}

static int name_cmp(const void *a, const void *b) { return strcmp(*(char *const *)a, *(char *const *)b); }

/* runs every regular file in dir (sorted; names starting with prefix if prefix is non-NULL)
 * through fn, or through the path is_mesh_input() picks if fn is NULL */
static int replay_dir(const char *dir, const char *prefix, OneFn fn, const char *label, int *failures) {
    DIR *d = opendir(dir);
    if (!d) {
        fprintf(stderr, "fuzz_replay: cannot open %s\n", dir);
        (*failures)++;
        return 0;
    }
    char **names = NULL;
    size_t nnames = 0, cap = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.') continue;
        if (prefix && strncmp(e->d_name, prefix, strlen(prefix)) != 0) continue;
        if (nnames == cap) {
            cap = cap ? 2 * cap : 64;
            char **nn = realloc(names, cap * sizeof *names);
            if (!nn) break;
            names = nn;
        }
        names[nnames++] = strdup(e->d_name);
    }
    closedir(d);
    if (nnames) qsort(names, nnames, sizeof *names, name_cmp);
    int accepted = 0, total = 0;
    for (size_t i = 0; i < nnames; i++) {
        char path[4096];
        snprintf(path, sizeof path, "%s/%s", dir, names[i]);
        struct stat st;
        if (stat(path, &st) == 0 && S_ISREG(st.st_mode)) {
            uint8_t *data;
            size_t len;
            if (read_all(path, &data, &len)) {
                fprintf(stderr, "fuzz_replay: cannot read %s\n", path);
                (*failures)++;
            } else {
                fprintf(stderr, "  %s\n", path); /* the last line names the culprit if it crashes */
                OneFn f = fn                               ? fn
                          : is_output_input(path)          ? fuzz_output_one
                          : strstr(path, "header") != NULL ? fuzz_mesh_header_one
                          : is_mesh_input(path)            ? fuzz_mesh_one
                                                           : fuzz_scene_one;
                accepted += f(data, len) == 0;
                total++;
                free(data);
            }
        }
        free(names[i]);
    }
    free(names);
    printf("fuzz_replay: %s: %d inputs from %s%s%s (%d accepted, %d rejected)\n", label, total, dir,
           prefix ? "/" : "", prefix ? prefix : "", accepted, total - accepted);
    return total;
}

/* fuzz_replay --log FILE [FIRST [LAST]]: the records of a fuzz_mesh_header_log input log
 * (4-byte little-endian length, bytes) numbered from 0, FIRST..LAST of them, through the header
 * path, each distinct input once (64-bit FNV-1a hashes), "#N" on stderr before record N runs,
 * so that under valgrind the last "#N" before an error names the input */
static int replay_log(int argc, char **argv) {
    FILE *f = fopen(argv[2], "rb");
    if (!f) {
        fprintf(stderr, "fuzz_replay: cannot read %s\n", argv[2]);
        return 1;
    }
    long first = argc > 3 ? atol(argv[3]) : 0, last = argc > 4 ? atol(argv[4]) : -1;
    size_t cap = (size_t)1 << 22;
    uint64_t *seen = calloc(cap, sizeof *seen);
    uint8_t len4[4];
    long idx = 0, ran = 0, accepted = 0, bad = 0;
    while (seen && fread(len4, 1, 4, f) == 4) {
        size_t n = (size_t)len4[0] | (size_t)len4[1] << 8 | (size_t)len4[2] << 16 | (size_t)len4[3] << 24;
        uint8_t *data = malloc(n ? n : 1); /* exactly sized, as in read_all */
        if (!data || fread(data, 1, n, f) != n) {
            free(data);
            bad = 1;
            break;
        }
        long i = idx++;
        uint64_t h = 14695981039346656037u;
        for (size_t k = 0; k < n; k++) h = (h ^ data[k]) * 1099511628211u;
        h |= 1; /* 0 marks an empty slot */
        size_t s = (size_t)h & (cap - 1);
        while (seen[s] && seen[s] != h) s = (s + 1) & (cap - 1);
        int skip = i < first || (last >= 0 && i > last) || seen[s] == h || ran >= (long)(cap / 2);
        if (!skip) {
            seen[s] = h;
            fprintf(stderr, "#%ld\n", i);
            accepted += fuzz_mesh_header_one(data, n) == 0;
            ran++;
        }
        free(data);
        if (last >= 0 && i >= last) break;
    }
    fclose(f);
    free(seen);
    printf("fuzz_replay: %ld records read from %s%s, %ld distinct ones replayed (%ld accepted)\n", idx, argv[2],
           bad ? " (the last one cut short)" : "", ran, accepted);
    return 0;
}

int main(int argc, char **argv) {
    int failures = 0;
    fuzz_mesh_init();
    if (argc > 2 && !strcmp(argv[1], "--log")) return replay_log(argc, argv);
    if (argc > 1) {
        for (int i = 1; i < argc; i++) {
            struct stat st;
            if (stat(argv[i], &st) == 0 && S_ISDIR(st.st_mode)) {
                replay_dir(argv[i], NULL, NULL, "scene/mesh/output", &failures);
            } else {
                int mesh = is_mesh_input(argv[i]), outp = is_output_input(argv[i]);
                int header = !outp && strstr(argv[i], "header") != NULL;
                OneFn fn = outp ? fuzz_output_one : header ? fuzz_mesh_header_one : mesh ? fuzz_mesh_one : fuzz_scene_one;
                uint8_t *data;
                size_t len;
                if (read_all(argv[i], &data, &len)) {
                    fprintf(stderr, "fuzz_replay: cannot read %s\n", argv[i]);
                    failures++;
                    continue;
                }
                int rc = fn(data, len);
                printf("fuzz_replay: %s: %s %s\n", outp ? "output" : header ? "mesh header" : mesh ? "mesh" : "scene", argv[i],
                       rc == 0 ? "accepted" : "rejected");
                free(data);
            }
        }
    } else {
        int n = 0;
        n += replay_dir("tests/fuzz/corpus_scene", NULL, fuzz_scene_one, "scene corpus", &failures);
        n += replay_dir("tests/fuzz/regressions", "scene-", fuzz_scene_one, "scene regressions", &failures);
        n += replay_dir("tests/fuzz/corpus_mesh", NULL, fuzz_mesh_one, "mesh corpus", &failures);
        n += replay_dir("tests/fuzz/regressions", "mesh-", fuzz_mesh_one, "mesh regressions", &failures);
        n += replay_dir("tests/fuzz/corpus_mesh_header", NULL, fuzz_mesh_header_one, "mesh header corpus", &failures);
        n += replay_dir("tests/fuzz/regressions", "header-", fuzz_mesh_header_one, "mesh header regressions",
                        &failures);
        n += replay_dir("tests/fuzz/corpus_output", NULL, fuzz_output_one, "output corpus", &failures);
        n += replay_dir("tests/fuzz/regressions", "output-", fuzz_output_one, "output regressions", &failures);
        if (n == 0) {
            fprintf(stderr, "fuzz_replay: no inputs found (run from the source root)\n");
            failures++;
        }
    }
    if (failures) fprintf(stderr, "fuzz_replay: %d failure(s)\n", failures);
    return failures ? 1 : 0;
}
