/* mesh: assimp import into owned arrays, vertex welding, and closed-solid checks.
 *
 * Design notes
 * - assimp's JoinIdenticalVertices only joins vertices that are equal in *all* attributes,
 *   so an STL file (one face normal per corner) or an OBJ with `f v//vn` normals or UV seams
 *   keeps several vertices at one position and every edge would look like a boundary. We
 *   therefore weld exactly equal positions ourselves after placement (a hash table, O(n)).
 *   Only bit-identical positions are welded: a tolerance weld can collapse thin features.
 * - The edge check packs each directed edge into one 64-bit key (undirected pair + a
 *   direction bit) and radix-sorts the keys, so 1,000,000 triangles take a fraction of a
 *   second and 2 x 24 MB of scratch.
 * - No assimp post-process that edits geometry is requested beyond what the topology checks
 *   need: FixInfacingNormals would silently hide an inverted mesh, FindDegenerates would
 *   silently drop the triangles mesh_check_solid should report. */
#define _DEFAULT_SOURCE /* madvise, MADV_HUGEPAGE */
#include "mesh.h"

#include <assimp/cfileio.h>
#include <assimp/cimport.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <malloc.h>
#include <math.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include "errors.h"
#include "vec3.h"

/* a triangle is degenerate when |(b-a) x (c-a)| <= MESH_DEGENERATE_REL * (longest edge)^2,
 * i.e. its smallest angle is below ~1e-10 rad (float-rounded input stays well above this) */
#define MESH_DEGENERATE_REL 1e-10
/* |volume| <= MESH_ZERO_VOLUME_REL * (bbox diagonal)^3 counts as zero volume */
#define MESH_ZERO_VOLUME_REL 1e-9


/* mesh_placement_default and mesh_free: mesh_data.c (core layer, no assimp) */

/* ---- welding ------------------------------------------------------------------------- */

/* hash of a position's 24 bytes (bit patterns: -0.0 and 0.0 are different positions) */
static uint64_t weld_hash(const double p[3]) {
    uint64_t h = 0x9E3779B97F4A7C15u;
    for (int k = 0; k < 3; k++) {
        uint64_t b;
        memcpy(&b, &p[k], sizeof b);
        h ^= b + 0x9E3779B97F4A7C15u + (h << 6) + (h >> 2);
        h *= 0xBF58476D1CE4E5B9u;
        h ^= h >> 31;
    }
    return h;
}

/* Welds bit-identical positions and drops unreferenced vertices, keeping the first-seen
 * order. Rewrites m->indices and m->vertices in place. Returns 0, or 1 on out of memory.
 * Equal positions are found with an open-addressing hash table on the positions' bytes
 * (linear time; a sort was most of a small mesh's load), so the group of a position is
 * represented by its smallest vertex id, the first one inserted. */
static int weld_vertices(Mesh *m) {
    int nv = m->nvertices;
    size_t ni = (size_t)m->ntriangles * 3;
    size_t cap = 16;
    while (cap < 2 * (size_t)nv) cap <<= 1;
    uint32_t *table = malloc(cap * sizeof *table);
    uint32_t *rep = malloc((size_t)nv * sizeof *rep);
    if (!table || !rep) {
        free(table);
        free(rep);
        return 1;
    }
    const uint32_t empty = UINT32_MAX;
    for (size_t k = 0; k < cap; k++) table[k] = empty;
    /* rep[v] = smallest id with the same position */
    for (int i = 0; i < nv; i++) {
        const double *p = &m->vertices[3 * (size_t)i];
        size_t slot = (size_t)weld_hash(p) & (cap - 1);
        for (;;) {
            uint32_t t = table[slot];
            if (t == empty) {
                table[slot] = (uint32_t)i;
                rep[i] = (uint32_t)i;
                break;
            }
            if (memcmp(&m->vertices[3 * (size_t)t], p, 3 * sizeof *p) == 0) {
                rep[i] = t;
                break;
            }
            slot = (slot + 1) & (cap - 1);
        }
    }
    free(table);
    /* mark referenced representatives, then number them in increasing old id */
    uint32_t *newid = malloc((size_t)nv * sizeof *newid);
    if (!newid) {
        free(rep);
        return 1;
    }
    const uint32_t unused = UINT32_MAX;
    for (int i = 0; i < nv; i++) newid[i] = unused;
    for (size_t k = 0; k < ni; k++) {
        m->indices[k] = rep[m->indices[k]];
        newid[m->indices[k]] = 0;
    }
    uint32_t count = 0;
    for (int i = 0; i < nv; i++) {
        if (newid[i] == unused) continue;
        newid[i] = count;
        v3_copy(&m->vertices[3 * (size_t)count], &m->vertices[3 * (size_t)i]); /* count <= i */
        count++;
    }
    for (size_t k = 0; k < ni; k++) m->indices[k] = newid[m->indices[k]];
    free(rep);
    free(newid);
    m->nvertices = (int)count;
    return 0;
}

/* area-weighted vertex normals and the bounding box; returns 1 on out of memory */
static int compute_normals_bbox(Mesh *m) {
    size_t nv = (size_t)m->nvertices;
    m->normals = calloc(nv * 3, sizeof *m->normals);
    if (!m->normals) return 1;
    for (int t = 0; t < m->ntriangles; t++) {
        const uint32_t *f = &m->indices[3 * (size_t)t];
        const double *a = &m->vertices[3 * (size_t)f[0]], *b = &m->vertices[3 * (size_t)f[1]],
                     *c = &m->vertices[3 * (size_t)f[2]];
        double e1[3], e2[3], n[3];
        v3_sub(e1, b, a);
        v3_sub(e2, c, a);
        v3_cross(n, e1, e2); /* length = 2 * area: area weighting */
        for (int k = 0; k < 3; k++) v3_add(&m->normals[3 * (size_t)f[k]], &m->normals[3 * (size_t)f[k]], n);
    }
    for (size_t i = 0; i < nv; i++) {
        double *n = &m->normals[3 * i];
        if (v3_normalize(n) == 0.0) v3_set(n, 0.0, 0.0, 1.0); /* only degenerate neighbours */
    }
    for (int k = 0; k < 3; k++) {
        m->bbox_min[k] = HUGE_VAL;
        m->bbox_max[k] = -HUGE_VAL;
    }
    for (size_t i = 0; i < nv; i++)
        for (int k = 0; k < 3; k++) {
            double x = m->vertices[3 * i + (size_t)k];
            if (x < m->bbox_min[k]) m->bbox_min[k] = x;
            if (x > m->bbox_max[k]) m->bbox_max[k] = x;
        }
    return 0;
}

/* ---- loading ------------------------------------------------------------------------- */

/* ---- reading and header checks ---------------------------------------------------- */

/* Reads a whole regular file into memory. Opened with O_NONBLOCK so that a FIFO never
 * blocks, refused unless fstat says regular file, at most MESH_MAX_BYTES. */
static int read_mesh_file(const char *path, char **out, size_t *len, char *err, size_t errsz) {
    *out = NULL;
    *len = 0;
    int fd = open(path, O_RDONLY | O_NONBLOCK | O_NOCTTY | O_CLOEXEC);
    if (fd < 0) return elbow_seterr(err, errsz, "mesh '%s': cannot open file: %s", path, strerror(errno));
    struct stat st;
    if (fstat(fd, &st) != 0) {
        int e = errno;
        close(fd);
        return elbow_seterr(err, errsz, "mesh '%s': cannot read file: %s", path, strerror(e));
    }
    if (!S_ISREG(st.st_mode)) {
        close(fd);
        return elbow_seterr(err, errsz, "mesh '%s': is %s; mesh files must be regular files", path,
                      S_ISDIR(st.st_mode) ? "a directory" : S_ISFIFO(st.st_mode) ? "a FIFO (named pipe)"
                      : S_ISCHR(st.st_mode) || S_ISBLK(st.st_mode) ? "a device" : "not a regular file");
    }
    if (st.st_size > (off_t)MESH_MAX_BYTES) {
        close(fd);
        return elbow_seterr(err, errsz, "mesh '%s': %lld bytes; mesh files are limited to %lld MiB", path,
                      (long long)st.st_size, (long long)(MESH_MAX_BYTES >> 20));
    }
    size_t cap = (size_t)st.st_size + 1, n = 0;
    char *buf = malloc(cap);
    if (!buf) {
        close(fd);
        return elbow_seterr(err, errsz, "mesh '%s': out of memory (%lld bytes)", path, (long long)st.st_size);
    }
    for (;;) { /* up to the size fstat gave + 1 byte: a file that grows meanwhile is cut there */
        ssize_t r = read(fd, buf + n, cap - n);
        if (r < 0 && errno == EINTR) continue;
        if (r < 0) {
            int e = errno;
            close(fd);
            free(buf);
            return elbow_seterr(err, errsz, "mesh '%s': cannot read file: %s", path, strerror(e));
        }
        if (r == 0 || (n += (size_t)r) == cap) break;
    }
    close(fd);
    if (n > (size_t)st.st_size) n = (size_t)st.st_size;
    *out = buf;
    *len = n;
    return 0;
}

static const char *path_ext(const char *path) {
    const char *slash = strrchr(path, '/'), *dot = strrchr(path, '.');
    return dot && (!slash || dot > slash) ? dot + 1 : "";
}

/* next whitespace-separated token of text[*pos..end) on the current line; 0 at the end of the line */
static size_t line_token(const char *t, size_t end, size_t *pos, const char **tok) {
    while (*pos < end && (t[*pos] == ' ' || t[*pos] == '\t' || t[*pos] == '\r')) (*pos)++;
    size_t s = *pos;
    while (*pos < end && !isspace((unsigned char)t[*pos])) (*pos)++;
    *tok = t + s;
    return *pos - s;
}

static int tok_is(const char *tok, size_t n, const char *word) { return n == strlen(word) && !memcmp(tok, word, n); }

/* a PLY element or property name as real files write them: a letter, then letters, digits or
 * '_', at most 31 characters (assimp reads a name like "4444...face" as a number: it reserved
 * gigabytes for one, tests/fuzz/fuzz_mesh_header: header-assimp-ply-numeric-name-oom) */
static int ply_name_ok(const char *tok, size_t n) {
    if (n == 0 || n > 31 || !isalpha((unsigned char)tok[0])) return 0;
    for (size_t i = 1; i < n; i++)
        if (!isalnum((unsigned char)tok[i]) && tok[i] != '_') return 0;
    return 1;
}

/* bytes of one binary PLY scalar type, 0 if unknown */
static int ply_type_size(const char *tok, size_t n) {
    static const struct { const char *name; int size; } types[] = {
        {"char", 1}, {"uchar", 1}, {"int8", 1}, {"uint8", 1}, {"short", 2}, {"ushort", 2}, {"int16", 2},
        {"uint16", 2}, {"int", 4}, {"uint", 4}, {"int32", 4}, {"uint32", 4}, {"float", 4}, {"float32", 4},
        {"double", 8}, {"float64", 8}};
    for (size_t i = 0; i < sizeof types / sizeof types[0]; i++)
        if (tok_is(tok, n, types[i].name)) return types[i].size;
    return 0;
}

/* what check_ply records of a PLY header, for the walk over the body */
enum { PLY_MAX_ELEMENTS = 16, PLY_MAX_PROPS = 32 };
typedef struct {
    char name[32];
    double count;
    int nprops;
    struct {
        int list;       /* a list property: count_size bytes of count, then count items */
        int size;       /* bytes of a scalar, or of one list item (binary) */
        int count_size; /* bytes of the list count (binary) */
        int count_signed;
    } props[PLY_MAX_PROPS];
} PlyElement;

static int ply_type_signed(const char *tok, size_t n) {
    return tok_is(tok, n, "char") || tok_is(tok, n, "int8") || tok_is(tok, n, "short") || tok_is(tok, n, "int16") ||
           tok_is(tok, n, "int") || tok_is(tok, n, "int32");
}

/* Walks the body of a PLY file along its header, checking that every list's count (each
 * face's number of indices, read from the data) fits in the bytes that are left before
 * assimp reserves memory for it: a flipped byte in one count would otherwise make assimp
 * allocate gigabytes (found by tests/fuzz/fuzz_mesh_header). Binary bodies are walked by
 * byte sizes, ASCII bodies by tokens. O(file size). */
/* the next value of an ASCII PLY body on the current line: blanks but not '\n' are skipped, so
 * an element's values never run onto the next line (assimp reads one element a line) */
static size_t ply_ascii_value(const char *t, size_t len, size_t *pos) {
    while (*pos < len && (t[*pos] == ' ' || t[*pos] == '\t')) (*pos)++;
    size_t s0 = *pos;
    while (*pos < len && !isspace((unsigned char)t[*pos])) (*pos)++;
    return s0;
}

/* an ASCII PLY value must be a whole number text (assimp's parser stops at the first other
 * byte and reads the rest differently); a carriage return only ends a line, before '\n' */
static int ply_ascii_number_ok(const char *t, size_t s0, size_t e) {
    char num[64];
    if (e - s0 >= sizeof num) return 1; /* long digit strings: the count checks judge them */
    memcpy(num, t + s0, e - s0);
    num[e - s0] = '\0';
    char *end = NULL;
    (void)strtod(num, &end);
    return end && *end == '\0' && end != num;
}

/* the index of an element's first list property, -1 if none */
static int first_list_prop(const PlyElement *el) {
    for (int k = 0; k < el->nprops; k++)
        if (el->props[k].list) return k;
    return -1;
}

static int walk_ply_body(const char *path, const char *t, size_t len, size_t pos, int binary, int big_endian,
                         const PlyElement *el, int nel, char *err, size_t errsz) {
    for (int e = 0; e < nel; e++) {
        for (double i = 0; i < el[e].count; i++) {
            if (!binary && i > 0) {
                /* the previous element's line must hold nothing more */
                while (pos < len && (t[pos] == ' ' || t[pos] == '\t')) pos++;
                if (pos + 1 < len && t[pos] == '\r' && t[pos + 1] == '\n') pos++;
                if (pos < len && t[pos] != '\n')
                    return elbow_seterr(err, errsz, "mesh '%s': PLY element '%s' %.0f: more values on its line than the "
                                              "header declares, or a stray byte", path, el[e].name, i - 1);
                if (pos < len) pos++;
            } else if (!binary && e > 0) {
                while (pos < len && (t[pos] == ' ' || t[pos] == '\t')) pos++;
                if (pos + 1 < len && t[pos] == '\r' && t[pos + 1] == '\n') pos++;
                if (pos < len && t[pos] != '\n')
                    return elbow_seterr(err, errsz, "mesh '%s': PLY element '%s': more values on its last line than the "
                                              "header declares, or a stray byte", path, el[e - 1].name);
                if (pos < len) pos++;
            }
            for (int k = 0; k < el[e].nprops; k++) {
                double items = 1.0;
                if (el[e].props[k].list) {
                    if (binary) {
                        int cs = el[e].props[k].count_size;
                        if ((size_t)cs > len - pos) goto short_file;
                        uint64_t v = 0;
                        for (int b = 0; b < cs; b++) {
                            unsigned char byte = (unsigned char)t[pos + (size_t)(big_endian ? b : cs - 1 - b)];
                            v = v << 8 | byte;
                        }
                        pos += (size_t)cs;
                        int neg = el[e].props[k].count_signed && (v >> (8 * cs - 1)) & 1;
                        if (neg)
                            return elbow_seterr(err, errsz, "mesh '%s': PLY element '%s' %.0f has a negative list count",
                                          path, el[e].name, i);
                        items = (double)v;
                    } else {
                        const char *tok;
                        size_t s0 = ply_ascii_value(t, len, &pos);
                        if (pos == s0) goto short_file;
                        tok = t + s0;
                        char num[32];
                        snprintf(num, sizeof num, "%.*s", (int)(pos - s0 < 31 ? pos - s0 : 31), tok);
                        char *end = NULL;
                        items = strtod(num, &end);
                        if (*end || !(items >= 0) || items != floor(items))
                            return elbow_seterr(err, errsz, "mesh '%s': PLY element '%s' %.0f has an invalid list count '%s'",
                                          path, el[e].name, i, num);
                    }
                    /* a face's index list (its first list) names at least 3 vertices: with empty
                     * face lists assimp 5.2 grew without bound (> 17 GB) on a following element
                     * (tests/fuzz/regressions/header-assimp-ply-edge-element-oom) */
                    if (items < 3 && !strcmp(el[e].name, "face") && k == first_list_prop(&el[e]))
                        return elbow_seterr(err, errsz,
                                            "mesh '%s': PLY face %.0f has %.0f vertex indices (a face needs at least 3)",
                                            path, i, items);
                }
                if (binary) {
                    double bytes = items * el[e].props[k].size;
                    if (bytes > (double)(len - pos)) {
                        if (el[e].props[k].list)
                            return elbow_seterr(err, errsz,
                                          "mesh '%s': PLY element '%s' %.0f: a list of %.0f entries runs past the end "
                                          "of the file (%zu bytes left)",
                                          path, el[e].name, i, items, len - pos);
                        goto short_file;
                    }
                    pos += (size_t)bytes;
                } else {
                    if (items * 2.0 > (double)(len - pos) + 1.0)
                        return elbow_seterr(err, errsz,
                                      "mesh '%s': PLY element '%s' %.0f: a list of %.0f entries runs past the end "
                                      "of the file (%zu bytes left)",
                                      path, el[e].name, i, items, len - pos);
                    for (double j = 0; j < items; j++) {
                        size_t s0 = ply_ascii_value(t, len, &pos);
                        if (pos == s0) goto short_file;
                        if (!ply_ascii_number_ok(t, s0, pos))
                            return elbow_seterr(err, errsz, "mesh '%s': PLY element '%s' %.0f: '%.*s' is not a number", path,
                                          el[e].name, i, (int)(pos - s0 < 24 ? pos - s0 : 24), t + s0);
                    }
                }
            }
        }
    }
    return 0;
short_file:
    return elbow_seterr(err, errsz, "mesh '%s': PLY body ends before the data its header describes", path);
}

/* A PLY header's element counts against the data that follows end_header: each element
 * needs at least its fixed-size properties' bytes (binary; a list at least its count) or
 * two characters per property (ASCII: a digit and a separator), and at least one byte. So
 * "element vertex 4000000000" in a 300-byte file is refused before assimp reserves memory
 * for it. Also refuses a header without end_header (assimp 5.2's header parser loops
 * forever on one: tests/fuzz/fuzz_mesh). */
static int check_ply(const char *path, const char *t, size_t len, char *err, size_t errsz) {
    size_t pos = 0, headlen = len < (1u << 20) ? len : (1u << 20);
    int binary = 0, big_endian = 0, have_element = 0, nel = 0, props_closed = 0;
    PlyElement el[PLY_MAX_ELEMENTS];
    double need = 0.0, elem_min = 0.0, count = 0.0, worst = -1.0, worst_count = 0.0;
    char ename[32] = "", worst_name[32] = "";
#define PLY_ADD_ELEMENT_()                                                                 \
    do {                                                                                   \
        double e_ = count * fmax(1.0, elem_min);                                           \
        need += e_;                                                                        \
        if (e_ > worst) {                                                                  \
            worst = e_;                                                                    \
            worst_count = count;                                                           \
            memcpy(worst_name, ename, sizeof worst_name);                                  \
        }                                                                                  \
    } while (0)
    while (pos < headlen) {
        /* a PLY header is printable ASCII: a stray byte inside a line (seen: 0xfc before
         * "element face 4") makes assimp split the line where this check does not, so the two
         * read different headers and assimp reserves gigabytes (tests/fuzz/fuzz_mesh_header:
         * header-assimp-ply-nonascii-header-oom) */
        for (size_t q = pos; q < headlen && t[q] != '\n'; q++) {
            unsigned char c = (unsigned char)t[q];
            if (c >= 0x7f || (c < 0x20 && c != '\t' && c != '\r'))
                return elbow_seterr(err, errsz, "mesh '%s': PLY header holds a byte 0x%02x that is not printable ASCII",
                              path, c);
        }
        /* every header line starts with its keyword: assimp does not read a line that starts
         * with blanks ("\r\t\r...end_header") as this check would, and crashed on one
         * (tests/fuzz/fuzz_mesh_header: header-assimp-ply-blank-line-segv) */
        if (pos >= headlen || !isalpha((unsigned char)t[pos]))
            return elbow_seterr(err, errsz, "mesh '%s': a PLY header line must start with its keyword (format, element, "
                                      "property, comment, obj_info, end_header), not a blank or an empty line", path);
        const char *tok;
        size_t n = line_token(t, headlen, &pos, &tok);
        if (tok_is(tok, n, "end_header")) {
            int has_vertex = 0;
            for (int e = 0; e < nel; e++) has_vertex |= !strcmp(el[e].name, "vertex") && el[e].count > 0;
            if (!has_vertex)
                return elbow_seterr(err, errsz, "mesh '%s': PLY header declares no vertices (no 'element vertex N', N > 0)",
                              path);
            while (pos < len && t[pos] != '\n') pos++;
            if (pos < len) pos++;
            if (have_element) PLY_ADD_ELEMENT_();
            double have = (double)(len - pos);
            if (need > have)
                return elbow_seterr(err, errsz,
                              "mesh '%s': PLY header promises more data than the file holds (at least %.0f "
                              "bytes of elements, %.0f bytes after the header; element '%s' count %.0f)",
                              path, need, have, worst_name, worst_count);
            return walk_ply_body(path, t, len, pos, binary, big_endian, el, nel, err, errsz);
        }
        if (tok_is(tok, n, "format")) {
            n = line_token(t, headlen, &pos, &tok);
            int ascii = tok_is(tok, n, "ascii");
            binary = tok_is(tok, n, "binary_little_endian") || tok_is(tok, n, "binary_big_endian");
            big_endian = tok_is(tok, n, "binary_big_endian");
            const char *ver;
            size_t nv = line_token(t, headlen, &pos, &ver);
            /* an unknown format is read by assimp some other way than this check assumes: a
             * garbled "binary_little_endia?" made it reserve 8.6 GB (tests/fuzz/fuzz_mesh_header:
             * header-assimp-ply-bad-format-oom) */
            if ((!ascii && !binary) || !tok_is(ver, nv, "1.0"))
                return elbow_seterr(err, errsz, "mesh '%s': PLY format line must be 'format ascii|binary_little_endian|"
                                          "binary_big_endian 1.0'", path);
        } else if (tok_is(tok, n, "obj_info")) {
            /* assimp ends an element's properties at an obj_info line (a property after it is not
             * the element's there): tests/fuzz/regressions/header-assimp-ply-obj-info-property-oom */
            if (have_element) props_closed = 1;
        } else if (tok_is(tok, n, "comment") || (tok_is(tok, n, "ply") && pos <= 4)) {
            /* nothing to check */
        } else if (n && !tok_is(tok, n, "element") && !tok_is(tok, n, "property")) {
            return elbow_seterr(err, errsz, "mesh '%s': unknown PLY header line starting '%.*s' (expected format, "
                                      "element, property, comment, obj_info or end_header)", path, (int)(n < 24 ? n : 24), tok);
        } else if (tok_is(tok, n, "property") && !have_element) {
            return elbow_seterr(err, errsz, "mesh '%s': PLY property before any element", path);
        } else if (tok_is(tok, n, "property") && props_closed) {
            return elbow_seterr(err, errsz, "mesh '%s': PLY property after an obj_info line: properties must follow "
                                      "their element (move obj_info before the elements)", path);
        } else if (tok_is(tok, n, "element")) {
            if (have_element) PLY_ADD_ELEMENT_();
            have_element = 1;
            props_closed = 0;
            elem_min = 0.0;
            n = line_token(t, headlen, &pos, &tok);
            if (!ply_name_ok(tok, n))
                return elbow_seterr(err, errsz, "mesh '%s': PLY element name '%.*s' is not a name (a letter, then letters, "
                                          "digits or '_', at most 31)", path, (int)(n < 40 ? n : 40), tok);
            snprintf(ename, sizeof ename, "%.*s", (int)(n < 31 ? n : 31), tok);
            /* each element once: assimp 5.2 sizes its vertex and face arrays by the first
             * 'vertex' / 'face' element and writes a second one's entries past their end (a
             * heap overflow no sanitizer sees in the uninstrumented library; valgrind does:
             * tests/fuzz/regressions/header-assimp-ply-duplicate-element-overflow) */
            for (int e = 0; e < nel; e++) {
                if (!strcmp(el[e].name, ename))
                    return elbow_seterr(err, errsz, "mesh '%s': PLY header declares element '%s' twice (each element "
                                              "once)", path, ename);
                /* assimp reads 'tristrips' into the same face array as 'face', sized by the first
                 * of them: the same overflow (tristrips 1, then face 3) */
                int faces_e = !strcmp(el[e].name, "face") || !strcmp(el[e].name, "tristrips");
                if (faces_e && (!strcmp(ename, "face") || !strcmp(ename, "tristrips")))
                    return elbow_seterr(err, errsz, "mesh '%s': PLY header declares both a 'face' and a 'tristrips' "
                                              "element (one of them only)", path);
            }
            n = line_token(t, headlen, &pos, &tok);
            char num[32];
            snprintf(num, sizeof num, "%.*s", (int)(n < 31 ? n : 31), tok);
            char *end = NULL;
            count = strtod(num, &end);
            const char *extra_e;
            if (!n || *end || !(count >= 0) || count != floor(count) || line_token(t, headlen, &pos, &extra_e))
                return elbow_seterr(err, errsz, "mesh '%s': PLY element '%s' has no valid count", path, ename);
            if (nel >= PLY_MAX_ELEMENTS)
                return elbow_seterr(err, errsz, "mesh '%s': more than %d elements in the PLY header", path, PLY_MAX_ELEMENTS);
            memset(&el[nel], 0, sizeof el[nel]);
            memcpy(el[nel].name, ename, sizeof el[nel].name);
            el[nel++].count = count;
        } else if (tok_is(tok, n, "property") && have_element) {
            PlyElement *pe = &el[nel - 1];
            if (pe->nprops >= PLY_MAX_PROPS)
                return elbow_seterr(err, errsz, "mesh '%s': more than %d properties of PLY element '%s'", path,
                              PLY_MAX_PROPS, pe->name);
            int k = pe->nprops++;
            n = line_token(t, headlen, &pos, &tok);
            if (tok_is(tok, n, "list")) {
                n = line_token(t, headlen, &pos, &tok);
                pe->props[k].list = 1;
                pe->props[k].count_size = ply_type_size(tok, n);
                pe->props[k].count_signed = ply_type_signed(tok, n);
                elem_min += binary ? fmax(1, ply_type_size(tok, n)) : 2.0;
                n = line_token(t, headlen, &pos, &tok);
                pe->props[k].size = ply_type_size(tok, n);
            } else {
                pe->props[k].size = ply_type_size(tok, n);
                elem_min += binary ? fmax(1, ply_type_size(tok, n)) : 2.0;
            }
            const char *pname, *extra;
            size_t npn = line_token(t, headlen, &pos, &pname), nex = line_token(t, headlen, &pos, &extra);
            if (!ply_name_ok(pname, npn) || nex)
                return elbow_seterr(err, errsz, "mesh '%s': PLY element '%s': a property line is 'property <type> <name>' "
                                          "or 'property list <type> <type> <name>'", path, pe->name);
            if (!pe->props[k].size || (pe->props[k].list && !pe->props[k].count_size))
                return elbow_seterr(err, errsz, "mesh '%s': PLY element '%s': unknown property type", path, pe->name);
        }
        /* header lines end at '\n' only ('\r' before it is blank): "...\rend_header" is not
         * an end_header line for assimp either, whose header parser then never ends
         * (found by tests/fuzz/fuzz_mesh_header: header-assimp-ply-cr-end-header-hang) */
        while (pos < headlen && t[pos] != '\n') pos++;
        if (pos < headlen) pos++;
    }
#undef PLY_ADD_ELEMENT_
    return elbow_seterr(err, errsz, "mesh '%s': PLY header without an end_header line", path);
}

/* An OFF header ("[ST][C][N][4][n]OFF", then vertex, face and edge counts, '#' comments
 * allowed) against the file size: a vertex needs at least "0 0 0\n" (6 bytes), a face "0\n"
 * (2 bytes). Files whose first token is not an OFF keyword are left to assimp. */
static int check_off(const char *path, const char *t, size_t len, char *err, size_t errsz) {
    size_t pos = 0;
    double counts[2];
    int got = 0, keyword = 0;
    while (pos < len && got < 2) {
        while (pos < len && isspace((unsigned char)t[pos])) pos++;
        if (pos < len && t[pos] == '#') {
            while (pos < len && t[pos] != '\n') pos++;
            continue;
        }
        size_t s = pos;
        while (pos < len && !isspace((unsigned char)t[pos]) && t[pos] != '#') pos++;
        size_t n = pos - s;
        if (!n) break;
        if (!keyword) {
            if (n < 3 || n > 8 || memcmp(t + pos - 3, "OFF", 3) != 0) return 0; /* not an OFF header */
            keyword = 1;
            continue;
        }
        /* a count is a whole number: assimp reads the leading digits of anything else and
         * ignores the rest ("1000000%" is a million to it: tests/fuzz/regressions/
         * mesh-assimp-off-count-suffix-oom), so a count that is not all digits is refused */
        double v = 0;
        for (size_t k = 0; k < n; k++) {
            if (!isdigit((unsigned char)t[s + k]))
                return elbow_seterr(err, errsz, "mesh '%s': OFF header: the %s count '%.*s' is not a whole number", path,
                              got ? "face" : "vertex", (int)(n < 40 ? n : 40), t + s);
            v = 10.0 * v + (t[s + k] - '0');
        }
        counts[got++] = v;
    }
    if (got < 2) return 0;
    double need = 6.0 * counts[0] + 2.0 * counts[1], have = (double)(len - pos);
    if (need > have)
        return elbow_seterr(err, errsz,
                      "mesh '%s': OFF header promises %.0f vertices and %.0f faces (at least %.0f bytes), "
                      "but only %.0f bytes follow",
                      path, counts[0], counts[1], need, have);
    return 0;
}

/* A binary STL (84-byte header whose bytes 80..83 hold the triangle count, little endian,
 * then 50 bytes per triangle) whose count needs more bytes than the file has: refused with
 * both numbers. A file starting with "solid" is ASCII STL (left to assimp) unless its size
 * is exactly that of a binary file of its count (assimp's own test). */
static int check_stl(const char *path, const char *t, size_t len, char *err, size_t errsz) {
    uint64_t count = 0;
    if (len >= 84) {
        const unsigned char *u = (const unsigned char *)t + 80;
        count = (uint64_t)u[0] | (uint64_t)u[1] << 8 | (uint64_t)u[2] << 16 | (uint64_t)u[3] << 24;
    }
    if (len >= 5 && !memcmp(t, "solid", 5) && (len < 84 || 84 + 50 * count != len)) return 0;
    if (len < 84)
        return elbow_seterr(err, errsz, "mesh '%s': binary STL shorter than its 84-byte header (%zu bytes)", path, len);
    if (84 + 50 * count > len)
        return elbow_seterr(err, errsz,
                      "mesh '%s': binary STL header says %llu triangles (%llu bytes) but the file has %zu bytes",
                      path, (unsigned long long)count, (unsigned long long)(84 + 50 * count), len);
    return 0;
}

/* ---- assimp file system: our buffer for the mesh, nothing else ----------------------- */

/* assimp reads the mesh through these callbacks from the buffer mesh_load() has checked
 * (no second open, no time-of-check gap); any other file it asks for (an OBJ's mtllib
 * material library, textures) is refused, so it never opens a FIFO, device or a file
 * outside the mesh. Materials are not used (bodies have a colour). */
typedef struct {
    const char *path; /* the mesh file, as given to aiImportFileEx */
    const char *data;
    size_t len;
} MemFS;

typedef struct {
    struct aiFile file;
    const char *data;
    size_t len, pos;
} MemFile;

static size_t memfile_read(struct aiFile *f, char *buf, size_t size, size_t count) {
    MemFile *m = (MemFile *)(void *)f;
    if (!size || !count) return 0;
    size_t avail = (m->len - m->pos) / size;
    if (count > avail) count = avail;
    memcpy(buf, m->data + m->pos, count * size);
    m->pos += count * size;
    return count;
}

static size_t memfile_write(struct aiFile *f, const char *buf, size_t size, size_t count) {
    (void)f; (void)buf; (void)size; (void)count;
    return 0;
}

static size_t memfile_tell(struct aiFile *f) { return ((MemFile *)(void *)f)->pos; }
static size_t memfile_size(struct aiFile *f) { return ((MemFile *)(void *)f)->len; }
static void memfile_flush(struct aiFile *f) { (void)f; }

static enum aiReturn memfile_seek(struct aiFile *f, size_t off, enum aiOrigin origin) {
    MemFile *m = (MemFile *)(void *)f;
    size_t base = origin == aiOrigin_SET ? 0 : origin == aiOrigin_CUR ? m->pos : m->len;
    if (off > m->len - base) return aiReturn_FAILURE;
    m->pos = base + off;
    return aiReturn_SUCCESS;
}

static struct aiFile *memfs_open(struct aiFileIO *io, const char *name, const char *mode) {
    const MemFS *fs = (const MemFS *)(void *)io->UserData;
    if (!name || strcmp(name, fs->path) != 0 || !mode || mode[0] != 'r') return NULL;
    MemFile *m = calloc(1, sizeof *m);
    if (!m) return NULL;
    m->file.ReadProc = memfile_read;
    m->file.WriteProc = memfile_write;
    m->file.TellProc = memfile_tell;
    m->file.FileSizeProc = memfile_size;
    m->file.SeekProc = memfile_seek;
    m->file.FlushProc = memfile_flush;
    m->data = fs->data;
    m->len = fs->len;
    return &m->file;
}

static void memfs_close(struct aiFileIO *io, struct aiFile *f) {
    (void)io;
    free(f);
}

/* ---- the heap assimp imports into ------------------------------------------------------ */

/* assimp 5.2's OBJ importer allocates and fills (memset) three 16 MiB line buffers for every
 * file (its IOStreamBuffer cache and the line it copies out of it), whatever the file's size.
 * Fresh memory costs a page fault per 4 KiB page on first touch, and those faults, not the
 * parsing, were most of `elbowsim check` on the shipped OBJ bones (about 13,000 of its 14,100
 * faults; bench/startup.sh). So, once before the first import:
 * - blocks below 64 MiB come from the heap and freed heap memory is kept (mallopt's mmap and
 *   trim thresholds), so every later import reuses the memory the first one touched;
 * - the first 64 MiB of that heap stretch is advised for transparent huge pages, so the
 *   first import touches it in 2 MiB pages (a no-op where the kernel's THP mode is "never").
 * The memory stays with the process (its peak resident size does not grow: the buffers were
 * resident during the import anyway). Allocators that ignore mallopt (ASan, valgrind) just
 * keep their own behaviour. */
#define MESH_IMPORT_HEAP_BYTES ((size_t)64 << 20)
static pthread_once_t import_heap_once = PTHREAD_ONCE_INIT;

static void import_heap_prepare(void) {
    if (!mallopt(M_MMAP_THRESHOLD, (int)MESH_IMPORT_HEAP_BYTES) || !mallopt(M_TRIM_THRESHOLD, (int)(2 * MESH_IMPORT_HEAP_BYTES)))
        return;
    char *block = malloc(MESH_IMPORT_HEAP_BYTES - 4096);
    if (!block) return;
    const uintptr_t huge = (uintptr_t)2 << 20;
    uintptr_t lo = ((uintptr_t)block + huge - 1) & ~(huge - 1);
    uintptr_t hi = ((uintptr_t)block + MESH_IMPORT_HEAP_BYTES - 4096) & ~(huge - 1);
    if (hi > lo) (void)madvise((void *)lo, hi - lo, MADV_HUGEPAGE); /* advice only: failure is fine */
    free(block); /* stays in the heap (trim threshold above), advised */
}

int mesh_load(const char *path, const MeshPlacement *placement, Mesh *out, char *err, size_t errsz) {
    if (err && errsz) err[0] = '\0';
    if (!out) return elbow_seterr(err, errsz, "mesh_load: no output Mesh given");
    memset(out, 0, sizeof *out);
    if (!path || !path[0]) return elbow_seterr(err, errsz, "mesh_load: empty file name");

    MeshPlacement pl = placement ? *placement : mesh_placement_default();
    if (!(isfinite(pl.scale) && pl.scale > 0.0))
        return elbow_seterr(err, errsz, "mesh '%s': scale must be finite and > 0 (got %g)", path, pl.scale);
    for (int k = 0; k < 3; k++)
        if (!isfinite(pl.translation[k]) || !isfinite(pl.rotation_deg[k]))
            return elbow_seterr(err, errsz, "mesh '%s': placement translation/rotation must be finite", path);

    /* our own read first: assimp's message for a missing file is vague, and every count in
     * a header is checked against the size before assimp allocates anything for it */
    char *data;
    size_t len;
    if (read_mesh_file(path, &data, &len, err, errsz)) return 1;
    if (len == 0) {
        free(data);
        return elbow_seterr(err, errsz, "mesh '%s': file is empty", path);
    }
    const char *ext = path_ext(path);
    int bad = 0;
    /* assimp takes the PLY magic in any case ("pLy" too, then hangs on a garbled header:
     * tests/fuzz/regressions/mesh-assimp-ply-mixed-case-magic-hang): the header check sees
     * whatever assimp would read as PLY, and a .ply file must start with the magic */
    if (len >= 3 && !strncasecmp(data, "ply", 3)) {
        if (memcmp(data, "ply", 3) || (len > 3 && data[3] != '\n' && data[3] != '\r'))
            bad = elbow_seterr(err, errsz, "mesh '%s': not a PLY file: its first line must be 'ply'", path);
        else bad = check_ply(path, data, len, err, errsz);
    } else if (!strcasecmp(ext, "ply")) {
        bad = elbow_seterr(err, errsz, "mesh '%s': not a PLY file: its first line must be 'ply'", path);
    }
    if (!bad && !strcasecmp(ext, "stl")) bad = check_stl(path, data, len, err, errsz);
    if (!bad && !strcasecmp(ext, "off"))
        bad = check_off(path, data, len, err, errsz);
    if (bad) {
        free(data);
        return 1;
    }

    /* Import, check, then post-process. assimp 5.2.5's importers can leave faces without
     * indices (an OFF header promising more faces than the file holds, a PLY face line with a
     * bad count) or with out-of-range indices, and aiProcess_Triangulate then aborts the whole
     * process on an ai_assert (found by tests/fuzz/fuzz_mesh). ValidateDataStructure catches
     * some of these, the loop below the rest, before any post-processing step runs. */
    (void)pthread_once(&import_heap_once, import_heap_prepare);
    MemFS fs = {path, data, len};
    struct aiFileIO io = {memfs_open, memfs_close, (aiUserData)(void *)&fs};
    const struct aiScene *sc = aiImportFileEx(path, aiProcess_ValidateDataStructure, &io);
    free(data); /* assimp has closed the file: the scene holds copies */
    if (!sc && strstr(aiGetErrorString(), "mNumMeshes is 0")) /* the validation's words for it */
        return elbow_seterr(err, errsz, "mesh '%s': file contains no meshes", path);
    if (!sc) return elbow_seterr(err, errsz, "mesh '%s': unreadable or unsupported format (assimp: %s)", path,
                           aiGetErrorString());
    for (unsigned i = 0; i < sc->mNumMeshes; i++) {
        const struct aiMesh *am = sc->mMeshes[i];
        for (unsigned f = 0; f < am->mNumFaces; f++) {
            const struct aiFace *face = &am->mFaces[f];
            unsigned bad = face->mNumIndices == 0 || !face->mIndices;
            for (unsigned k = 0; !bad && k < face->mNumIndices; k++) bad = face->mIndices[k] >= am->mNumVertices;
            if (bad) {
                aiReleaseImport(sc);
                return elbow_seterr(err, errsz, "mesh '%s': broken file: face %u of mesh %u has no or out-of-range vertex indices",
                              path, f, i);
            }
        }
    }
    /* no aiProcess_JoinIdenticalVertices: weld_vertices() does the same job after placement
     * in a fraction of the time (1M triangles: 3.1 s -> 1.9 s for OBJ, 2.4 s -> 0.5 s PLY) */
    const unsigned flags = aiProcess_Triangulate | aiProcess_PreTransformVertices | aiProcess_SortByPType;
    sc = aiApplyPostProcessing(sc, flags);
    if (!sc) return elbow_seterr(err, errsz, "mesh '%s': assimp post-processing failed (%s)", path, aiGetErrorString());
    if (sc->mNumMeshes == 0 || !sc->mMeshes) {
        aiReleaseImport(sc);
        return elbow_seterr(err, errsz, "mesh '%s': file contains no meshes", path);
    }

    /* count triangle faces (points and lines are skipped) */
    size_t nv = 0, nt = 0;
    for (unsigned i = 0; i < sc->mNumMeshes; i++) {
        const struct aiMesh *am = sc->mMeshes[i];
        size_t tri = 0;
        for (unsigned f = 0; f < am->mNumFaces; f++) tri += am->mFaces[f].mNumIndices == 3;
        if (tri == 0) continue;
        nv += am->mNumVertices;
        nt += tri;
    }
    if (nt == 0) {
        unsigned nmeshes = sc->mNumMeshes; /* read before the release: sc is freed there */
        aiReleaseImport(sc);
        return elbow_seterr(err, errsz, "mesh '%s': file contains no triangles (%u mesh(es) of points/lines only)",
                      path, nmeshes);
    }
    if (nv >= (size_t)INT32_MAX || nt * 3 >= (size_t)INT32_MAX) {
        aiReleaseImport(sc);
        return elbow_seterr(err, errsz, "mesh '%s': too large (%zu vertices, %zu triangles)", path, nv, nt);
    }

    out->vertices = malloc(nv * 3 * sizeof *out->vertices);
    out->indices = malloc(nt * 3 * sizeof *out->indices);
    if (!out->vertices || !out->indices) {
        aiReleaseImport(sc);
        mesh_free(out);
        return elbow_seterr(err, errsz, "mesh '%s': out of memory (%zu vertices, %zu triangles)", path, nv, nt);
    }

    double R[9];
    m3_from_xyz_body(R, DEG2RAD(pl.rotation_deg[0]), DEG2RAD(pl.rotation_deg[1]), DEG2RAD(pl.rotation_deg[2]));
    size_t vbase = 0, tcount = 0;
    for (unsigned i = 0; i < sc->mNumMeshes; i++) {
        const struct aiMesh *am = sc->mMeshes[i];
        size_t tri = 0;
        for (unsigned f = 0; f < am->mNumFaces; f++) tri += am->mFaces[f].mNumIndices == 3;
        if (tri == 0) continue;
        for (unsigned v = 0; v < am->mNumVertices; v++) {
            double p[3] = {pl.scale * (double)am->mVertices[v].x, pl.scale * (double)am->mVertices[v].y,
                           pl.scale * (double)am->mVertices[v].z};
            double *q = &out->vertices[3 * (vbase + v)];
            m3_mulv(q, R, p);
            v3_add(q, q, pl.translation);
        }
        for (unsigned f = 0; f < am->mNumFaces; f++) {
            const struct aiFace *face = &am->mFaces[f];
            if (face->mNumIndices != 3) continue;
            for (int k = 0; k < 3; k++) {
                if (face->mIndices[k] >= am->mNumVertices) { /* never trust an importer's indices */
                    aiReleaseImport(sc);
                    mesh_free(out);
                    return elbow_seterr(err, errsz, "mesh '%s': face %u has vertex index %u out of range (%u vertices)",
                                  path, f, face->mIndices[k], am->mNumVertices);
                }
                out->indices[3 * tcount + (size_t)k] = (uint32_t)(vbase + face->mIndices[k]);
            }
            tcount++;
        }
        vbase += am->mNumVertices;
    }
    aiReleaseImport(sc);
    out->nvertices = (int)nv;
    out->ntriangles = (int)nt;

    for (size_t i = 0; i < nv * 3; i++)
        if (!isfinite(out->vertices[i])) {
            mesh_free(out);
            return elbow_seterr(err, errsz, "mesh '%s': vertex %zu has a non-finite coordinate", path, i / 3);
        }
    if (weld_vertices(out) || compute_normals_bbox(out)) {
        mesh_free(out);
        return elbow_seterr(err, errsz, "mesh '%s': out of memory", path);
    }
    return 0;
}

/* ---- checks -------------------------------------------------------------------------- */

double mesh_signed_volume(const Mesh *m) {
    if (!m || m->ntriangles <= 0 || m->nvertices <= 0) return 0.0;
    /* relative to a vertex of the mesh (exact for a closed mesh, less cancellation than the
     * origin when the mesh is far from it) */
    const double *r = &m->vertices[0];
    double v6 = 0.0;
    for (int t = 0; t < m->ntriangles; t++) {
        const uint32_t *f = &m->indices[3 * (size_t)t];
        double a[3], b[3], c[3], bc[3];
        v3_sub(a, &m->vertices[3 * (size_t)f[0]], r);
        v3_sub(b, &m->vertices[3 * (size_t)f[1]], r);
        v3_sub(c, &m->vertices[3 * (size_t)f[2]], r);
        v3_cross(bc, b, c);
        v6 += v3_dot(a, bc);
    }
    return v6 / 6.0;
}

/* LSD radix sort of 64-bit keys, 16 bits per pass; passes where all keys share the digit are
 * skipped. tmp has n entries. The result ends up in keys. */
static int key_cmp(const void *a, const void *b) {
    uint64_t u = *(const uint64_t *)a, v = *(const uint64_t *)b;
    return (u > v) - (u < v);
}

static void radix_sort_u64(uint64_t *keys, uint64_t *tmp, size_t n) {
    enum { BITS = 16, NB = 1 << BITS };
    size_t *count = malloc(NB * sizeof *count);
    if (!count) { /* out of memory for 512 kB of counters: sort without them */
        qsort(keys, n, sizeof *keys, key_cmp);
        return;
    }
    uint64_t *src = keys, *dst = tmp;
    for (int pass = 0; pass < 64 / BITS; pass++) {
        int shift = pass * BITS;
        memset(count, 0, NB * sizeof *count);
        for (size_t i = 0; i < n; i++) count[(src[i] >> shift) & (NB - 1)]++;
        if (n > 0 && count[(src[0] >> shift) & (NB - 1)] == n) continue; /* all equal */
        size_t sum = 0;
        for (size_t d = 0; d < NB; d++) {
            size_t c = count[d];
            count[d] = sum;
            sum += c;
        }
        for (size_t i = 0; i < n; i++) dst[count[(src[i] >> shift) & (NB - 1)]++] = src[i];
        uint64_t *s = src;
        src = dst;
        dst = s;
    }
    if (src != keys) memcpy(keys, src, n * sizeof *keys);
    free(count);
}

static int tri_key_cmp(const void *a, const void *b) {
    const uint32_t *u = a, *v = b;
    for (int k = 0; k < 3; k++)
        if (u[k] != v[k]) return (u[k] > v[k]) - (u[k] < v[k]);
    return 0;
}

/* connected components of the triangles through shared edges' vertices (union-find on
 * vertices); returns the count of components that have triangles, -1 on out of memory */
static long count_shells(const Mesh *m) {
    uint32_t *parent = malloc((size_t)m->nvertices * sizeof *parent);
    if (!parent) return -1;
    for (int i = 0; i < m->nvertices; i++) parent[i] = (uint32_t)i;
    for (int t = 0; t < m->ntriangles; t++)
        for (int k = 1; k < 3; k++) {
            uint32_t a = m->indices[3 * (size_t)t], b = m->indices[3 * (size_t)t + (size_t)k];
            while (parent[a] != a) a = parent[a] = parent[parent[a]];
            while (parent[b] != b) b = parent[b] = parent[parent[b]];
            if (a != b) parent[a < b ? b : a] = a < b ? a : b;
        }
    long n = 0;
    for (int i = 0; i < m->nvertices; i++)
        if (parent[i] == (uint32_t)i) n++; /* every vertex is referenced (mesh_load drops the rest) */
    free(parent);
    return n;
}

int mesh_defects(const Mesh *m, MeshDefects *d, char *err, size_t errsz) {
    memset(d, 0, sizeof *d);
    if (err && errsz) err[0] = '\0';
    if (!m || !m->vertices || !m->indices || m->nvertices <= 0 || m->ntriangles <= 0)
        return elbow_seterr(err, errsz, "mesh is empty (no vertices or no triangles)");
    if (m->nvertices >= INT32_MAX) return elbow_seterr(err, errsz, "mesh has too many vertices (%d)", m->nvertices);
    size_t nt = (size_t)m->ntriangles, ne = 3 * nt;
    for (size_t k = 0; k < ne; k++)
        if (m->indices[k] >= (uint32_t)m->nvertices)
            return elbow_seterr(err, errsz, "triangle %zu has vertex index %u out of range (%d vertices)", k / 3,
                          m->indices[k], m->nvertices);

    /* degenerate triangles: repeated index or (near-)zero area */
    for (size_t t = 0; t < nt; t++) {
        const uint32_t *f = &m->indices[3 * t];
        int bad = f[0] == f[1] || f[1] == f[2] || f[2] == f[0];
        if (!bad) {
            const double *a = &m->vertices[3 * (size_t)f[0]], *b = &m->vertices[3 * (size_t)f[1]],
                         *c = &m->vertices[3 * (size_t)f[2]];
            double e0[3], e1[3], e2[3], n[3];
            v3_sub(e0, b, a);
            v3_sub(e1, c, b);
            v3_sub(e2, a, c);
            v3_cross(n, e0, e2);
            double l2 = fmax(v3_dot(e0, e0), fmax(v3_dot(e1, e1), v3_dot(e2, e2)));
            bad = !(v3_norm(n) > MESH_DEGENERATE_REL * l2);
        }
        if (bad && d->degenerate++ == 0) d->first_degenerate = t;
    }

    /* edges: key = (min << 33) | (max << 1) | (direction a > b) */
    uint64_t *keys = malloc(ne * sizeof *keys), *tmp = malloc(ne * sizeof *tmp);
    if (!keys || !tmp) {
        free(keys);
        free(tmp);
        return elbow_seterr(err, errsz, "mesh check: out of memory (%zu triangles)", nt);
    }
    size_t nk = 0;
    for (size_t t = 0; t < nt; t++)
        for (int k = 0; k < 3; k++) {
            uint64_t a = m->indices[3 * t + (size_t)k], b = m->indices[3 * t + (size_t)((k + 1) % 3)];
            if (a == b) continue; /* counted as degenerate */
            uint64_t lo = a < b ? a : b, hi = a < b ? b : a;
            keys[nk++] = (lo << 33) | (hi << 1) | (uint64_t)(a > b);
        }
    if (ne >= 4096) radix_sort_u64(keys, tmp, nk);
    else qsort(keys, nk, sizeof *keys, key_cmp);
    free(tmp);
    for (size_t i = 0; i < nk;) {
        size_t j = i, fwd = 0, bwd = 0;
        while (j < nk && (keys[j] >> 1) == (keys[i] >> 1)) {
            if (keys[j] & 1) bwd++;
            else fwd++;
            j++;
        }
        size_t uses = fwd + bwd;
        if (uses == 1) d->boundary_edges++;
        else if (uses > 2) d->nonmanifold_edges++;
        else if (fwd != 1) d->winding_edges++; /* two uses, same direction */
        i = j;
    }
    free(keys);

    /* duplicated triangles (the same three vertices, in any order: a doubled shell) */
    uint32_t *tri = malloc(ne * sizeof *tri);
    if (!tri) return elbow_seterr(err, errsz, "mesh check: out of memory (%zu triangles)", nt);
    for (size_t t = 0; t < nt; t++) {
        uint32_t a = m->indices[3 * t], b = m->indices[3 * t + 1], c = m->indices[3 * t + 2], x;
        if (a > b) x = a, a = b, b = x;
        if (b > c) x = b, b = c, c = x;
        if (a > b) x = a, a = b, b = x;
        tri[3 * t] = a, tri[3 * t + 1] = b, tri[3 * t + 2] = c;
    }
    qsort(tri, nt, 3 * sizeof *tri, tri_key_cmp);
    for (size_t t = 1; t < nt; t++)
        if (!tri_key_cmp(&tri[3 * t], &tri[3 * (t - 1)])) d->duplicate_triangles++;
    free(tri);
    long shells = count_shells(m);
    if (shells < 0) return elbow_seterr(err, errsz, "mesh check: out of memory (%d vertices)", m->nvertices);
    d->shells = (size_t)shells;

    /* volume: only meaningful for a closed, consistently wound surface */
    d->closed = d->boundary_edges == 0 && d->winding_edges == 0 && d->nonmanifold_edges == 0;
    d->signed_volume = mesh_signed_volume(m);
    double diag[3];
    v3_sub(diag, m->bbox_max, m->bbox_min);
    double dd = v3_norm(diag);
    d->zero_volume = d->closed && !(fabs(d->signed_volume) > MESH_ZERO_VOLUME_REL * dd * dd * dd);
    d->inverted = d->closed && !d->zero_volume && d->signed_volume < 0.0;
    return 0;
}

int mesh_defects_any(const MeshDefects *d) {
    return !d->closed || d->duplicate_triangles || d->degenerate || d->zero_volume || d->inverted;
}

void mesh_defects_text(const MeshDefects *d, char *out, size_t outsz) {
    size_t len = 0;
    if (outsz) out[0] = '\0';
#define MESH_APPEND_(...)                                                                  \
    do {                                                                                   \
        if (len < outsz) {                                                                 \
            int w_ = snprintf(out + len, outsz - len, "%s", len ? "; " : "");              \
            if (w_ > 0) len += (size_t)w_;                                                 \
        }                                                                                  \
        if (len < outsz) {                                                                 \
            int w_ = snprintf(out + len, outsz - len, __VA_ARGS__);                        \
            if (w_ > 0) len += (size_t)w_;                                                 \
        }                                                                                  \
    } while (0)
    if (d->boundary_edges) MESH_APPEND_("open: %zu boundary edge(s) used by only one triangle", d->boundary_edges);
    if (d->nonmanifold_edges)
        MESH_APPEND_("non-manifold: %zu edge(s) shared by more than two triangles", d->nonmanifold_edges);
    if (d->duplicate_triangles)
        MESH_APPEND_("duplicated: %zu triangle(s) repeated on the same vertices (a doubled shell?)",
                     d->duplicate_triangles);
    if (d->winding_edges)
        MESH_APPEND_("inconsistent winding: %zu edge(s) used twice in the same direction", d->winding_edges);
    if (d->degenerate)
        MESH_APPEND_("degenerate: %zu zero-area triangle(s) (first: triangle %zu)", d->degenerate, d->first_degenerate);
    if (d->zero_volume) MESH_APPEND_("zero volume (%.3g m^3)", d->signed_volume);
    if (d->inverted) MESH_APPEND_("inverted: normals point inward (signed volume %.6g m^3)", d->signed_volume);
#undef MESH_APPEND_
}

int mesh_check_solid(const Mesh *m, char *err, size_t errsz) {
    MeshDefects d;
    if (mesh_defects(m, &d, err, errsz)) return 1;
    if (!mesh_defects_any(&d)) return 0;
    char buf[512];
    mesh_defects_text(&d, buf, sizeof buf);
    return elbow_seterr(err, errsz, "mesh is not a valid closed solid (%d vertices, %d triangles): %s", m->nvertices,
                  m->ntriangles, buf);
}
