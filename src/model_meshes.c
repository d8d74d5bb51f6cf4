/* Mesh loading for a model (io layer): the part of finalizing that needs assimp and Qhull.
 *
 * A mesh is drawn whatever its topology; only mass properties integrated over it need a closed
 * solid. So an open or non-manifold mesh is accepted (with a warning that counts its defects)
 * for a body whose mass, COM and inertia are explicit, or whose mass comes from the mesh's
 * convex hull (mass_from: convex_hull); it is refused only when its own volume would give the
 * mass. Every body's problem is collected before failing, so one `check` lists them all. */
#include "model_meshes.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "hull.h"
#include "mesh.h"
#include "model_check.h"
#include "model_report.h"

/* appends "; text" (or "text") to buf */
static void append(char *buf, size_t cap, const char *text) {
    size_t len = strlen(buf);
    if (len + 3 >= cap) return;
    snprintf(buf + len, cap - len, "%s%s", len ? "; " : "", text);
}

int model_finalize(ElbowModel *m, ElbowError *err) {
    char problems[1700] = "";
    int nbad = 0, ndefective = 0;
    for (int i = 0; i < m->nbodies; i++) {
        BodyDef *b = &m->bodies[i];
        if (!b->mesh_path[0]) continue;
        char msg[1024] = "", line[1400];
        if (mesh_load(b->mesh_path, &b->placement, &m->meshes[i], msg, sizeof msg) ||
            mesh_defects(&m->meshes[i], &m->mesh_defects[i], msg, sizeof msg)) {
            snprintf(line, sizeof line, "body '%s': %.600s", b->name, msg);
            append(problems, sizeof problems, line);
            nbad++;
            continue;
        }
        const MeshDefects *d = &m->mesh_defects[i];
        if (mesh_defects_any(d)) {
            char what[512];
            mesh_defects_text(d, what, sizeof what);
            if (b->mass_source == MASS_EXPLICIT)
                model_add_warning(m, "body '%s' (mesh %.200s): not a closed solid (%.400s); drawn as it is, mass, COM "
                                     "and inertia are the explicit ones",
                                  b->name, b->mesh_path, what);
            else if (b->mass_from == MASS_MESH_HULL)
                model_add_warning(m, "body '%s' (mesh %.200s): not a closed solid (%.400s); drawn as it is, mass "
                                     "properties from its convex hull",
                                  b->name, b->mesh_path, what);
            else {
                snprintf(line, sizeof line, "body '%s' (mesh %.300s, %d triangles): not a closed solid, so its %s "
                                            "would be wrong: %.500s",
                         b->name, b->mesh_path, m->meshes[i].ntriangles,
                         b->mass_source == MASS_FROM_DENSITY ? "mass from density x volume"
                                                             : "centre of mass and inertia",
                         what);
                append(problems, sizeof problems, line);
                nbad++;
                ndefective++;
                continue;
            }
        }
        if (b->mass_from == MASS_MESH_HULL && b->mass_source != MASS_EXPLICIT &&
            hull_of_mesh(&m->meshes[i], &m->hulls[i], msg, sizeof msg)) {
            snprintf(line, sizeof line, "body '%s' (mesh %.300s): %.600s", b->name, b->mesh_path, msg);
            append(problems, sizeof problems, line);
            nbad++;
            continue;
        }
        double ext = 0;
        for (int k = 0; k < 3; k++) ext = fmax(ext, m->meshes[i].bbox_max[k] - m->meshes[i].bbox_min[k]);
        if (ext > 1.0)
            model_add_warning(m,
                              "body '%s': mesh is %.3g m long: implausible for a bone; is the mesh in "
                              "millimetres? (set scale: 0.001)",
                              b->name, ext);
        else if (ext < 0.01)
            model_add_warning(m, "body '%s': mesh is only %.3g m long: implausible for a bone; check scale",
                              b->name, ext);
    }
    if (nbad)
        return elbow_fail(err, ELBOW_EXIT_MESH,
                          "%s: %d bod%s cannot be used: %s%s", m->scene_path, nbad, nbad == 1 ? "y" : "ies", problems,
                          ndefective ? ". For each body that is not a closed solid, either give mass, com and inertia "
                                       "(the mesh is then only drawn), or set mass_from: convex_hull (mass properties "
                                       "of the mesh's convex hull, which encloses a concave bone), or repair the mesh "
                                       "(close its holes, remove duplicated and non-manifold faces, e.g. with MeshLab "
                                       "or Blender's 3D-Print toolbox)"
                                     : "");
    if (model_derive(m, err)) return err->code;
    if (check_fit_tendon_slack(m, err)) return err->code;
    model_report_check_segments(m);
    check_model_placement(m);
    return 0;
}
