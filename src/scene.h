/* Scene files: YAML -> validated ElbowModel (and back, as the resolved scene). */
#ifndef ELBOW_SCENE_H
#define ELBOW_SCENE_H

#include "errors.h"
#include "model.h"
#include "stree.h"

/* parses `path` (with its includes), applies the `--set` overrides in order, validates
 * every key and value, and fills `m` (model_init first). Meshes are NOT loaded here:
 * call model_finalize(). Returns 0, or an ELBOW_EXIT_* code with a message naming
 * file:line:col and the key. */
int scene_load(const char *path, const char *const *overrides, int noverrides, ElbowModel *m,
               ElbowError *err);
/* reads a bones file (elbowsim register): a mapping `bodies:` with the keys of model.bodies;
 * a body may leave out its mass (mass_source MASS_EXPLICIT with mass 0 then). Fills only
 * m->bodies and m->nbodies (model_init first). */
int scene_load_bodies(const char *path, ElbowModel *m, ElbowError *err);
/* the same from an already merged tree (tests, fuzzing); `scene_path` labels the model */
int scene_from_tree(SNode *root, const char *scene_path, ElbowModel *m, ElbowError *err);
/* writes the fully resolved model (every key, defaults filled in) as a scene file that
 * scene_load() reads back to the same model */
int scene_write_resolved(const ElbowModel *m, FILE *f);
/* the same with every body's mesh named mesh_dir/<scene_resolved_mesh_name> (relative to the
 * written file, which run folders keep next to their copies of the meshes: the folder can be
 * moved and shared); mesh_dir NULL = the meshes' real paths, as scene_write_resolved */
int scene_write_resolved_in(const ElbowModel *m, const char *mesh_dir, FILE *f);
/* the file name of body b's mesh copy in a run folder: <body name><the mesh's extension> */
void scene_resolved_mesh_name(const BodyDef *b, char *out, size_t cap);
/* the scene reference (every key: unit, default, range, help): markdown table or plain text */
void scene_print_reference(FILE *f, int markdown);

#endif
