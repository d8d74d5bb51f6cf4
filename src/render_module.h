/* The renderer module (elbowsim-render.so: render.c with OSMesa, loaded on first use by
 * render_loader.c): the table of render.h's entry points it hands to the library.
 * Loading OSMesa pulls in LLVM (~87 ms of library loading and relocation), which a process
 * that draws no frame (check, a run without frames, the API without render) never pays. */
#ifndef ELBOW_RENDER_MODULE_H
#define ELBOW_RENDER_MODULE_H

#include "render.h"

#define RENDER_MODULE_FILE "elbowsim-render.so"
#define RENDER_MODULE_SYMBOL "elbow_render_module"
#define RENDER_MODULE_ABI 2 /* bumped when this table or a type it passes changes */

typedef struct {
    int abi;          /* RENDER_MODULE_ABI */
    size_t model_size; /* sizeof(ElbowModel) and sizeof(SimState) the module was built with */
    size_t state_size;
    Renderer *(*create)(const ElbowModel *m, const RenderDef *r, ElbowError *err);
    int (*draw)(Renderer *rd, const ElbowModel *m, const SimState *s, ElbowError *err);
    const unsigned char *(*pixels)(const Renderer *rd);
    int (*width)(const Renderer *rd);
    int (*height)(const Renderer *rd);
    int (*write_png)(const Renderer *rd, const char *path, ElbowError *err);
    int (*project)(const Renderer *rd, const double world[3], double *px, double *py);
    void (*destroy)(Renderer *rd);
    void (*view_target)(const Renderer *rd, double target[3]);
    double (*fit_distance)(const ElbowModel *m, const RenderDef *r);
    int (*check_def)(const RenderDef *r, ElbowError *err);
    void (*frame_box)(const Renderer *rd, int box[4], int *band_top, int *band_bottom);
} RenderModule;

/* the module's one exported symbol */
typedef const RenderModule *(*RenderModuleEntry)(void);

#endif
