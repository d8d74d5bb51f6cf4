/* hull: the convex hull of a mesh's vertices as a closed, outward-wound mesh (Qhull, the
 * reentrant libqhull_r). Used for mass properties of a mesh that is not a closed solid
 * (`mass_from: convex_hull`): the hull is always closed, so its mass, centre of mass and
 * inertia are those of a convex solid that encloses the bone (an overestimate of the volume
 * of a concave bone; stated in the model report). */
#ifndef ELBOW_HULL_H
#define ELBOW_HULL_H

#include <stddef.h>

#include "mesh.h"

/* out = the convex hull of in's vertices (triangles, counter-clockwise seen from outside,
 * vertices in in's frame; normals NULL). Returns 0, or non-zero with Qhull's message in err
 * (fewer than 4 points, all points coplanar, out of memory); *out zeroed then. */
int hull_of_mesh(const Mesh *in, Mesh *out, char *err, size_t errsz);

#endif
