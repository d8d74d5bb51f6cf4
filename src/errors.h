/* Exit codes and the error-message buffer shared by every module.
 *
 * Error levels:
 *   bad user input     a code and a message in an ElbowError (file:line:col, the key, what was
 *                      expected); never aborts
 *   internal errors    (a bug, e.g. a muscle law registered without a hook) ELBOW_EXIT_INTERNAL
 *                      through the same ElbowError: reported and handled, never an abort
 *   numerical trouble  while running, detected by the step's check stage (sim.h): non-fatal
 *                      conditions are counted as warnings (SimWarning, in metadata.yaml);
 *                      a non-finite or exploding state is a fault, ELBOW_EXIT_SIM_FAULT */
#ifndef ELBOW_ERRORS_H
#define ELBOW_ERRORS_H

#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>

enum {
    ELBOW_OK = 0,
    ELBOW_EXIT_INTERNAL = 1,   /* a bug: please report */
    ELBOW_EXIT_USAGE = 2,      /* bad command line */
    ELBOW_EXIT_SCENE = 3,      /* scene file: syntax, unknown key, wrong type, bad value, bad name */
    ELBOW_EXIT_MESH = 4,       /* mesh file missing, unreadable, open, inverted, degenerate */
    ELBOW_EXIT_GEOMETRY = 5,   /* the joints described cannot form the elbow mechanism */
    ELBOW_EXIT_SIM_FAULT = 6,  /* NaN or exploding state during the run */
    ELBOW_EXIT_OUTPUT = 7,     /* output folder: exists, not writable, outside the output root */
    ELBOW_EXIT_RENDER = 8,     /* offscreen GL context or frame writing failed */
    ELBOW_EXIT_INTERRUPTED = 130 /* SIGINT / SIGTERM: output flushed and marked interrupted */
};

typedef struct {
    int code;        /* one of the ELBOW_EXIT_* codes, 0 = no error */
    char msg[2048];  /* "file:line:col: key: what was expected" */
} ElbowError;

/* records the first error only; later calls keep the first message (the root cause) */
static inline int elbow_fail(ElbowError *e, int code, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static inline int elbow_fail(ElbowError *e, int code, const char *fmt, ...) {
    if (e && e->code == 0) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(e->msg, sizeof e->msg, fmt, ap);
        va_end(ap);
        e->code = code;
    }
    return code;
}

/* writes a formatted message into a caller's buffer (if any) and returns 1, for the mesh, hull
 * and mass-property modules, which report into char buffers: `return elbow_seterr(...)` */
static inline int elbow_seterr(char *err, size_t errsz, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 3, 4)))
#endif
    ;
static inline int elbow_seterr(char *err, size_t errsz, const char *fmt, ...) {
    if (err && errsz > 0) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err, errsz, fmt, ap);
        va_end(ap);
    }
    return 1;
}

#endif
