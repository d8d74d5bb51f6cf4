/* hull: convex hull through Qhull (libqhull_r, the reentrant library: no global state, so
 * several models may be finalized in parallel threads). Options "Qt": triangulated output,
 * so every facet is a triangle; Qhull's facet normals point outward, which fixes each
 * triangle's winding. */
#include "hull.h"

#include <libqhull_r/qhull_ra.h>

#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "errors.h"
#include "vec3.h"


int hull_of_mesh(const Mesh *in, Mesh *out, char *err, size_t errsz) {
    memset(out, 0, sizeof *out);
    if (!in || in->nvertices < 4) return elbow_seterr(err, errsz, "convex hull: needs at least 4 vertices, the mesh has %d",
                                                in ? in->nvertices : 0);
    /* Qhull's messages go to a memory stream, quoted in ours */
    char *qmsg = NULL;
    size_t qlen = 0;
    FILE *qerr = open_memstream(&qmsg, &qlen);
    if (!qerr) return elbow_seterr(err, errsz, "convex hull: out of memory");
    qhT qh_qh;
    qhT *qh = &qh_qh;
    qh_zero(qh, qerr);
    char options[] = "qhull Qt";
    int rc = qh_new_qhull(qh, 3, in->nvertices, in->vertices, False, options, NULL, qerr);
    int fail = 0;
    if (!rc) {
        int nf = qh->num_facets, nv = qh->num_vertices;
        int *newid = malloc((size_t)in->nvertices * sizeof *newid);
        out->vertices = malloc((size_t)nv * 3 * sizeof *out->vertices);
        out->indices = malloc((size_t)nf * 3 * sizeof *out->indices);
        if (!newid || !out->vertices || !out->indices) {
            fail = elbow_seterr(err, errsz, "convex hull: out of memory (%d facets)", nf);
        } else {
            for (int i = 0; i < in->nvertices; i++) newid[i] = -1;
            vertexT *vertex;
            FORALLvertices {
                int id = qh_pointid(qh, vertex->point);
                if (id < 0 || id >= in->nvertices || newid[id] >= 0) continue;
                newid[id] = out->nvertices;
                v3_copy(&out->vertices[3 * (size_t)out->nvertices], &in->vertices[3 * (size_t)id]);
                out->nvertices++;
            }
            facetT *facet;
            FORALLfacets {
                if (!facet->simplicial || qh_setsize(qh, facet->vertices) != 3) {
                    fail = elbow_seterr(err, errsz, "convex hull: a facet is not a triangle");
                    break;
                }
                uint32_t t[3];
                int k = 0;
                vertexT **vertexp;
                FOREACHvertex_(facet->vertices) {
                    int id = qh_pointid(qh, vertex->point);
                    t[k++] = (uint32_t)(id >= 0 && id < in->nvertices ? newid[id] : 0);
                }
                const double *a = &out->vertices[3 * (size_t)t[0]], *b = &out->vertices[3 * (size_t)t[1]],
                             *c = &out->vertices[3 * (size_t)t[2]];
                double e1[3], e2[3], n[3];
                v3_sub(e1, b, a);
                v3_sub(e2, c, a);
                v3_cross(n, e1, e2);
                if (v3_dot(n, facet->normal) < 0) { /* outward = Qhull's normal */
                    uint32_t x = t[1];
                    t[1] = t[2];
                    t[2] = x;
                }
                memcpy(&out->indices[3 * (size_t)out->ntriangles], t, sizeof t);
                out->ntriangles++;
            }
        }
        free(newid);
    }
    qh_freeqhull(qh, !qh_ALL);
    int curlong, totlong;
    qh_memfreeshort(qh, &curlong, &totlong);
    fclose(qerr);
    if (rc && !fail) {
        /* Qhull's first line says what went wrong (e.g. "QH6154 Qhull precision error: initial
         * simplex is flat") */
        char *nl = qmsg ? strchr(qmsg, '\n') : NULL;
        if (nl) *nl = '\0';
        fail = elbow_seterr(err, errsz, "convex hull failed (the points may be coplanar): %.300s",
                      qmsg && qmsg[0] ? qmsg : "Qhull error");
    }
    free(qmsg);
    if (fail) {
        mesh_free(out);
        return 1;
    }
    for (int k = 0; k < 3; k++) {
        out->bbox_min[k] = in->bbox_min[k];
        out->bbox_max[k] = in->bbox_max[k];
    }
    return 0;
}
