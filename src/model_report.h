/* model_report: what the model's bodies are made of, with where each number comes from
 * (core layer: pure, writes text to a FILE).
 *
 * Per body: mass, centre of mass, principal moments of inertia, volume, bounding box and a
 * guess of the mesh file's unit, each with its source: "explicit" (the scene gives it), "mesh"
 * (integrated over the closed mesh), "hull" (over its convex hull, mass_from: convex_hull) or
 * "none". Per segment (upper arm; forearm; hand, or forearm and hand together): the mass
 * against de Leva 1996 (J Biomech 29(9):1223-1230, Table 4: segment mass as a fraction of body
 * mass, male and female) for model.body_mass_kg. `elbowsim check` prints it; a run writes it
 * as model_report.yaml in its folder and a summary in metadata.yaml. */
#ifndef ELBOW_MODEL_REPORT_H
#define ELBOW_MODEL_REPORT_H

#include <stdio.h>

#include "model.h"

typedef enum { REPORT_EXPLICIT = 0, REPORT_MESH, REPORT_HULL, REPORT_NONE } ReportSource;
extern const char *const report_source_names[4]; /* explicit, mesh, hull, none */

typedef struct {
    double mass;              /* [kg] the body alone (not its welded children) */
    double com[3];            /* [m] reference frame */
    double principal[3];      /* [kg m^2] principal moments about the COM, ascending */
    double volume;            /* [m^3] of the closed mesh or the hull; 0 when none */
    double density;           /* [kg/m^3] mass / volume (0 without a volume) */
    ReportSource mass_source, com_source, inertia_source, volume_source;
    int has_mesh;
    double bbox_min[3], bbox_max[3]; /* [m] reference frame (mesh placed) */
    double file_extent;       /* longest bounding-box side in the file's own units */
    const char *unit_guess;   /* "m", "cm" or "mm": the unit in which that extent is a bone's
                                 length (0.25 m nearest on a log scale) */
    int scale_matches;        /* 1 when the body's scale is that unit's (1, 0.01, 0.001) */
} BodyReport;

/* a segment of de Leva's table and the bodies of the model that make it */
typedef struct {
    const char *name;         /* "upper_arm", "forearm", "hand", "forearm_and_hand" */
    double mass;              /* [kg] the bodies' own masses summed */
    double expected_male, expected_female; /* [kg] de Leva 1996 fraction x body mass */
    double ratio;             /* mass / mean of the two expectations */
    int nbodies;
    int bodies[ELBOW_MAX_BODIES];
} SegmentReport;

void model_report_body(const ElbowModel *m, int body, BodyReport *r);
/* the segments present in the model (at most 3) into seg[]; returns the count */
int model_report_segments(const ElbowModel *m, SegmentReport seg[3]);
/* a warning for every segment outside 0.3x-3x its expectation (both sexes' range);
 * returns the number added */
int model_report_check_segments(ElbowModel *m);
/* the whole report as YAML at `indent` spaces (a mapping: body_mass_kg, bodies, segments);
 * returns nonzero when a write failed */
int model_report_write(FILE *f, const ElbowModel *m, int indent);

#endif
