/* Exit codes and the error-message buffer shared by every module.
 *
 * Three error levels (STYLE.md 6): bad user input returns a code and a message in an
 * ElbowError (never aborts); programmer errors use ELBOW_ASSERT; numerical trouble while
 * running is detected in the state and ends the run with ELBOW_EXIT_SIM_FAULT. */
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

#define ELBOW_ASSERT(cond)                                                                  \
    do {                                                                                    \
        if (!(cond)) {                                                                      \
            fprintf(stderr, "elbowsim: internal error: %s:%d: assertion '%s' failed; please " \
                            "report this with the scene file\n", __FILE__, __LINE__, #cond); \
            abort();                                                                        \
        }                                                                                   \
    } while (0)

#endif
