/* landmarks: anatomical landmarks read from files exported by 3D Slicer (io layer).
 *
 *   .mrk.json  Slicer markups JSON (markups-schema-v1.0.x): "markups": [{"type": "Fiducial",
 *              "coordinateSystem": "LPS" | "RAS", "controlPoints": [{"label": ..., "position":
 *              [x, y, z], "positionStatus": "defined" | ...}, ...]}]. Parsed by libfyaml in JSON
 *              mode (stree_load_json). A missing coordinateSystem means LPS (the schema's default).
 *              Points whose positionStatus is not "defined" (missing, undefined, preview) are skipped.
 *   .fcsv      the legacy markups fiducial CSV: comment lines "# CoordinateSystem = LPS" (or RAS;
 *              Slicer 4.4-4.10 wrote 0 = RAS, 1 = LPS; no such line = RAS, the old default) and
 *              "# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID" (the
 *              columns are found by name; without the line, this legacy order), then one point a line.
 *
 * The landmark's name is its label. Points are converted to the coordinate system `coords`
 * (the body's mesh_coordinates): LPS and RAS differ by the sign of x and y. Units are the file's
 * (Slicer: millimetres), i.e. the mesh file's units; the body's scale applies as to its mesh. */
#ifndef ELBOW_LANDMARKS_H
#define ELBOW_LANDMARKS_H

#include "errors.h"
#include "model.h"

/* reads `path` (by its extension) into out[0..*n) (name, file_point, where); names are not
 * checked here. Returns 0 or ELBOW_EXIT_SCENE with "file:line:col: ..." in err. */
int landmarks_read_file(const char *path, MeshCoordinates coords, LandmarkDef *out, int max, int *n,
                        ElbowError *err);

#endif
