/* Wall and CPU time per drawn frame (issue 16, frames):
 *   build/bench/elbow_bench_frames [frames] [antialias]     (run from the source folder)
 * scenes/elbow.yaml after 200 steps (the state elbow_bench's render rows draw), 640x480,
 * render_draw only (no PNG), llvmpipe threads as `elbowsim run --frames` sets them; 10 frames
 * first to warm up, then `frames` (default 400) at `antialias` (default 2, the scene default).
 * CPU time is the process's (CLOCK_PROCESS_CPUTIME_ID: all threads), which a loaded machine
 * moves less than the wall clock. ELBOW_RENDER_FBO=0 draws into OSMesa's own buffer (the
 * path before "Frames, third pass" in bench/results.md). */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "render.h"
#include "run.h"
#include "sim.h"

static double clock_s(clockid_t c) {
    struct timespec t;
    clock_gettime(c, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv) {
    int nf = argc > 1 ? atoi(argv[1]) : 400, aa = argc > 2 ? atoi(argv[2]) : 2;
    if (nf < 1) nf = 400;
    static ElbowModel m;
    ElbowError err = {0, ""};
    if (run_load_model("scenes/elbow.yaml", NULL, 0, &m, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    int lp = run_set_render_threads(RUN_FRAME_THREADS);
    SimState *s = sim_create(&m, &err);
    if (!s) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    for (int k = 0; k < 200; k++) sim_step(s);
    RenderDef r = m.render;
    r.enabled = 1;
    r.width = 640;
    r.height = 480;
    r.antialias = aa;
    Renderer *rd = render_create(&m, &r, &err);
    if (!rd) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    for (int k = 0; k < 10; k++)
        if (render_draw(rd, &m, s, &err)) {
            fprintf(stderr, "%s\n", err.msg);
            return 1;
        }
    double w0 = clock_s(CLOCK_MONOTONIC), c0 = clock_s(CLOCK_PROCESS_CPUTIME_ID);
    for (int k = 0; k < nf; k++)
        if (render_draw(rd, &m, s, &err)) {
            fprintf(stderr, "%s\n", err.msg);
            return 1;
        }
    double w = clock_s(CLOCK_MONOTONIC) - w0, c = clock_s(CLOCK_PROCESS_CPUTIME_ID) - c0;
    printf("render_draw 640x480 antialias %d, %d frames (LP_NUM_THREADS=%d): %.3f ms/frame wall, %.3f ms/frame CPU, "
           "%.1f frames/s\n", aa, nf, lp, 1e3 * w / nf, 1e3 * c / nf, nf / w);
    render_destroy(rd);
    sim_destroy(s);
    model_free(&m);
    return 0;
}
