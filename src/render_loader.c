/* render_loader: render.h's renderer, loaded on first use from the module
 * elbowsim-render.so (render_module.h). Until a frame is asked for, OSMesa and LLVM are not
 * in the process.
 *
 * Where the module is looked for, in order (the first that loads wins):
 *   1. $ELBOW_RENDER_MODULE (a path to the .so);
 *   2. next to the code of this library (dladdr): <dir>/, <dir>/.., <dir>/elbowsim/,
 *      <dir>/../lib/elbowsim/, <dir>/../<libdir>/elbowsim/ -- the build tree (build/elbowsim,
 *      build/bench/...) and any install prefix (bin/elbowsim, lib/libelbowsim.so);
 *   3. the install folder and the build folder this library was configured with.
 * A module that is missing or of another build is ELBOW_EXIT_RENDER with every path tried. */
#define _GNU_SOURCE /* dladdr */
#include "render_module.h"

#include <dlfcn.h>
#include <limits.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "model.h"
#include "sim.h"

static const RenderModule *g_module;
static char g_load_error[3072];
static pthread_once_t g_once = PTHREAD_ONCE_INIT;

/* tries one path (resolved: no "bin/../lib" in messages); 1 if the module is loaded */
static int try_load(const char *given, size_t *used) {
    char real[PATH_MAX];
    const char *path = realpath(given, real) ? real : given;
    void *h = dlopen(path, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        const char *e = dlerror();
        int n = snprintf(g_load_error + *used, sizeof g_load_error - *used, "%s%s", *used ? "; " : "",
                         e ? e : path);
        if (n > 0) *used = *used + (size_t)n < sizeof g_load_error ? *used + (size_t)n : sizeof g_load_error - 1;
        return 0;
    }
    RenderModuleEntry entry;
    void *sym = dlsym(h, RENDER_MODULE_SYMBOL);
    memcpy(&entry, &sym, sizeof entry);
    const RenderModule *t = entry ? entry() : NULL;
    if (!t || t->abi != RENDER_MODULE_ABI || t->model_size != sizeof(ElbowModel) ||
        t->state_size != sizeof(SimState)) {
        int n = snprintf(g_load_error + *used, sizeof g_load_error - *used,
                         "%s%s: not a renderer module of this elbowsim build", *used ? "; " : "", path);
        if (n > 0) *used = *used + (size_t)n < sizeof g_load_error ? *used + (size_t)n : sizeof g_load_error - 1;
        dlclose(h);
        return 0;
    }
    g_module = t;
    return 1;
}

static void load_module(void) {
    size_t used = 0;
    char path[8192];
    const char *env = getenv("ELBOW_RENDER_MODULE");
    if (env && env[0]) {
        try_load(env, &used);
        return; /* an explicit choice is never second-guessed */
    }
    Dl_info info;
    if (dladdr((const void *)&g_once, &info) && info.dli_fname && strchr(info.dli_fname, '/')) {
        char dir[4096];
        snprintf(dir, sizeof dir, "%s", info.dli_fname);
        *strrchr(dir, '/') = '\0';
        static const char *const rel[] = {"", "/..", "/elbowsim", "/../lib/elbowsim", "/../" ELBOW_INSTALL_LIBDIR "/elbowsim"};
        for (size_t k = 0; k < sizeof rel / sizeof rel[0]; k++) {
            snprintf(path, sizeof path, "%s%s/" RENDER_MODULE_FILE, dir, rel[k]);
            if (try_load(path, &used)) return;
        }
    }
    static const char *const fixed[] = {ELBOW_RENDER_MODULE_INSTALL_DIR, ELBOW_RENDER_MODULE_BUILD_DIR};
    for (size_t k = 0; k < sizeof fixed / sizeof fixed[0]; k++) {
        snprintf(path, sizeof path, "%s/" RENDER_MODULE_FILE, fixed[k]);
        if (try_load(path, &used)) return;
    }
}

/* the module, or NULL with err set */
static const RenderModule *module(ElbowError *err) {
    pthread_once(&g_once, load_module);
    if (!g_module && err)
        elbow_fail(err, ELBOW_EXIT_RENDER, "cannot load the renderer module " RENDER_MODULE_FILE " (set ELBOW_RENDER_MODULE to its path): %.900s",
                   g_load_error);
    return g_module;
}

/* a Renderer exists only once the module is loaded: the calls on one use it directly */
Renderer *render_create(const ElbowModel *m, const RenderDef *r, ElbowError *err) {
    const RenderModule *t = module(err);
    return t ? t->create(m, r, err) : NULL;
}
int render_draw(Renderer *rd, const ElbowModel *m, const SimState *s, ElbowError *err) {
    return g_module->draw(rd, m, s, err);
}
const unsigned char *render_pixels(const Renderer *rd) { return g_module->pixels(rd); }
int render_width(const Renderer *rd) { return g_module->width(rd); }
int render_height(const Renderer *rd) { return g_module->height(rd); }
int render_write_png(const Renderer *rd, const char *path, ElbowError *err) {
    return g_module->write_png(rd, path, err);
}
int render_project(const Renderer *rd, const double world[3], double *px, double *py) {
    return g_module->project(rd, world, px, py);
}
void render_destroy(Renderer *rd) {
    if (rd) g_module->destroy(rd);
}
void render_view_target(const Renderer *rd, double target[3]) { g_module->view_target(rd, target); }
void render_frame_box(const Renderer *rd, int box[4], int *band_top, int *band_bottom) {
    g_module->frame_box(rd, box, band_top, band_bottom);
}
double render_fit_distance(const ElbowModel *m, const RenderDef *r) {
    const RenderModule *t = module(NULL);
    return t ? t->fit_distance(m, r) : 0.0;
}
int render_check_def(const RenderDef *r, ElbowError *err) {
    const RenderModule *t = module(err);
    return t ? t->check_def(r, err) : ELBOW_EXIT_RENDER;
}
