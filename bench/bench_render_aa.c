/* Frame rate of the renderer with and without anti-aliasing (issue 17):
 *   build/bench/elbow_bench_render_aa [frames]
 * scenes/elbow.yaml (run from the source folder) at flexion 69 deg, pronation 17 deg,
 * 640x480, render_draw only (no PNG encoding); antialias 1 (off), 2 (2x2 supersampling, the
 * default), 3 (3x3), each with range framing (camera fitted once) and pose framing (refitted
 * every frame). Prints the best of 5 runs of `frames` frames (default 60) in frames/s. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <stdlib.h>
#include <time.h>

#include "render.h"
#include "run.h"
#include "sim.h"

static double now_s(void) {
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

int main(int argc, char **argv) {
    int frames = argc > 1 ? atoi(argv[1]) : 60;
    if (frames < 1) frames = 60;
    static ElbowModel m;
    ElbowError err = {0, ""};
    if (run_load_model("scenes/elbow.yaml", NULL, 0, &m, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    SimState *s = sim_create(&m, &err);
    if (!s) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    sim_set_coordinates(s, 1.2, 0.3, 0, 0);
    printf("| antialias | framing | frames/s (640x480, render_draw, best of 5 x %d) |\n|---|---|---|\n", frames);
    for (int aa = 1; aa <= 3; aa++)
        for (int fr = 0; fr < 2; fr++) {
            RenderDef r = m.render;
            r.antialias = aa;
            r.framing = fr ? FRAMING_POSE : FRAMING_RANGE;
            Renderer *rd = render_create(&m, &r, &err);
            if (!rd) {
                fprintf(stderr, "%s\n", err.msg);
                return 1;
            }
            double best = 1e30;
            for (int rep = 0; rep < 5; rep++) {
                double t0 = now_s();
                for (int k = 0; k < frames; k++)
                    if (render_draw(rd, &m, s, &err)) {
                        fprintf(stderr, "%s\n", err.msg);
                        return 1;
                    }
                double dt = (now_s() - t0) / frames;
                if (dt < best) best = dt;
            }
            printf("| %d | %s | %.0f |\n", aa, framing_names[r.framing], 1.0 / best);
            render_destroy(rd);
        }
    sim_destroy(s);
    model_free(&m);
    return 0;
}
