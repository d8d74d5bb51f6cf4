/* Muscle paths: via points, conditional points and wrapping cylinders.
 *
 * Geometry only (no force law): path length, lengthening speed, moment arms, and the
 * direction of the tension at each point. Works on world-frame points computed from the
 * body poses in SimState. */
#ifndef ELBOW_PATH_H
#define ELBOW_PATH_H

#include "sim.h"

/* fills the geometry stage of muscle i (active points, length, speed, moment arms) */
void path_update(SimState *s, int i);
/* applies tension T [N] of muscle i along its current path, segment by segment (each
 * point is pulled towards its neighbours; wrap arcs press on the wrap's body) */
void path_apply_tension(SimState *s, int i, double tension);
/* world-frame polyline of muscle i for drawing: the active points with each wrap arc
 * sampled; returns the number of points written (at most max). Read-only. */
int path_polyline(const SimState *s, int i, double (*out)[3], int max);

#endif
