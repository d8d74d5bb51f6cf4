/* libFuzzer harness: binary STL and PLY headers -> mesh_load (the fuzz_mesh oracles).
 *
 * The counts in a mesh header decide how much an importer allocates, so this harness puts
 * them where mutations reach them directly:
 *  - byte 0 's' (or any even byte but 'p'): binary STL. Bytes 1..4 are the triangle count
 *    (little endian), the rest the triangle records; the harness adds the 80-byte header.
 *  - byte 0 'p' (or any odd byte): PLY. The bytes up to the first NUL are the header lines
 *    after "ply\n" (format, element, property, comments), the bytes after it the body;
 *    the harness adds "ply\n" and "end_header\n".
 * The file then goes through fuzz_mesh_one() (tests/fuzz/fuzz_mesh.c): a failing mesh_load
 * leaves the Mesh zeroed with a message, a loaded mesh is checked. tests/fuzz/run.sh runs
 * it with -malloc_limit_mb=64: an input of at most 4 kB that makes anything allocate more
 * than 64 MB (a count trusted before it was checked against the size) is a crash.
 * replay.c includes this file with ELBOW_FUZZ_REPLAY defined. */
#ifndef _DEFAULT_SOURCE
#define _DEFAULT_SOURCE 1 /* madvise, MADV_HUGEPAGE (fuzz_alloc.h) */
#endif
#define ELBOW_FUZZ_MESH_NO_MAIN 1
#include "fuzz_mesh.c"

/* builds the mesh file for one input; returns its size (0 if the input is too short) */
static size_t fuzz_header_build(const uint8_t *data, size_t size, uint8_t *out, size_t cap) {
    if (size < 1) return 0;
    int ply = data[0] == 'p' || (data[0] != 's' && (data[0] & 1));
    size_t n = 0;
    if (!ply) {
        if (size < 5 || 1 + 84 + size > cap) return 0;
        out[n++] = 's';
        static const char head[80] = "binary STL from fuzz_mesh_header";
        memcpy(out + n, head, 80);
        n += 80;
        memcpy(out + n, data + 1, size - 1); /* count, then the records */
        return n + size - 1;
    }
    const uint8_t *nul = memchr(data + 1, 0, size - 1);
    size_t hlen = nul ? (size_t)(nul - (data + 1)) : size - 1;
    size_t blen = nul ? size - 1 - hlen - 1 : 0;
    if (1 + 4 + hlen + 11 + blen > cap) return 0;
    out[n++] = 'p';
    memcpy(out + n, "ply\n", 4);
    n += 4;
    memcpy(out + n, data + 1, hlen);
    n += hlen;
    memcpy(out + n, "end_header\n", 11);
    n += 11;
    if (blen) memcpy(out + n, nul + 1, blen);
    return n + blen;
}

static int fuzz_mesh_header_one(const uint8_t *data, size_t size) {
    static uint8_t buf[1 + 84 + 4 + 11 + 65536];
    size_t n = fuzz_header_build(data, size, buf, sizeof buf);
    if (!n) return 1;
    return fuzz_mesh_one(buf, n);
}

#ifndef ELBOW_FUZZ_REPLAY
/* fuzz_mesh_header_log (the same harness with ELBOW_FUZZ_LOG_INPUTS): every PLY input is
 * appended to the file $FUZZ_LOG as a 4-byte little-endian length and the bytes, so that a
 * campaign's inputs that never added coverage can be replayed afterwards ("fuzz_replay --log
 * FILE", e.g. under valgrind, which sees writes inside the uninstrumented assimp that ASan
 * misses). Its test of the selector byte is a coverage-instrumented branch, so its seeded
 * campaign is not step for step fuzz_mesh_header's. */
#ifdef ELBOW_FUZZ_LOG_INPUTS
static FILE *fuzz_log_file;
#endif

int LLVMFuzzerInitialize(int *argc, char ***argv);
int LLVMFuzzerInitialize(int *argc, char ***argv) {
    (void)argc;
    (void)argv;
    fuzz_mesh_init();
#ifdef ELBOW_FUZZ_LOG_INPUTS
    const char *log_path = getenv("FUZZ_LOG");
    if (!log_path || !(fuzz_log_file = fopen(log_path, "ab"))) {
        fprintf(stderr, "fuzz_mesh_header_log: set FUZZ_LOG to a writable file\n");
        exit(2);
    }
#endif
    return 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
#ifdef ELBOW_FUZZ_LOG_INPUTS
    if (size > 0 && (data[0] == 'p' || (data[0] != 's' && (data[0] & 1)))) {
        uint8_t len[4] = {(uint8_t)size, (uint8_t)(size >> 8), (uint8_t)(size >> 16), (uint8_t)(size >> 24)};
        fwrite(len, 1, 4, fuzz_log_file);
        fwrite(data, 1, size, fuzz_log_file);
        fflush(fuzz_log_file); /* the inputs before a crash are the point */
    }
#endif
    fuzz_mesh_header_one(data, size);
    return 0;
}
#endif
