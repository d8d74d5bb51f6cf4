/* render_module: the entry point of elbowsim-render.so (render_module.h), the module built
 * from render.c and linked with OSMesa. Its one exported symbol hands render.c's functions
 * to render_loader.c. */
#include "render_module.h"

#include "model.h"
#include "sim.h"

__attribute__((visibility("default"))) const RenderModule *elbow_render_module(void);

const RenderModule *elbow_render_module(void) {
    static const RenderModule table = {
        RENDER_MODULE_ABI, sizeof(ElbowModel), sizeof(SimState), render_create, render_draw, render_pixels,
        render_width, render_height, render_write_png, render_project, render_destroy, render_view_target,
        render_fit_distance, render_check_def, render_frame_box};
    return &table;
}
