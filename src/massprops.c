/* massprops: mesh mass properties through ODE, with the ODE 0.16 trimesh workarounds.
 *
 * ODE 0.16 dMassSetTrimesh has two faults worked around here:
 *  - it integrates in the geom's current world frame, so the geom is created in no space and
 *    left at the identity;
 *  - for a mesh whose COM c is off the origin it returns the inertia about the origin with
 *    the parallel-axis term m(|c|²E - c cᵀ) counted twice. We compute c ourselves and hand
 *    ODE vertices shifted by -c, so that term is ~m(1e-17 m)²; the residual c2 that ODE
 *    reports is removed with the same correction (translate, then subtract once more). */
#include "massprops.h"
#include <ode/ode.h>

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "errors.h"
#include "vec3.h"

_Static_assert(sizeof(dTriIndex) == sizeof(uint32_t), "Mesh.indices must be usable as dTriIndex");
_Static_assert(sizeof(dReal) == sizeof(double), "elbowsim needs double-precision ODE");

/* relative tolerance for the triangle inequality of principal moments (float-rounded meshes) */
#define MASSPROPS_TRIANGLE_REL 1e-9


/* volume and centroid of the solid bounded by the mesh (divergence theorem, tetrahedra to
 * vertex 0); returns the signed volume */
static double mesh_volume_centroid(const Mesh *m, double c[3]) {
    const double *r = &m->vertices[0];
    double v6 = 0.0, s[3] = {0, 0, 0};
    for (int t = 0; t < m->ntriangles; t++) {
        const uint32_t *f = &m->indices[3 * (size_t)t];
        double a[3], b[3], d[3], bd[3];
        v3_sub(a, &m->vertices[3 * (size_t)f[0]], r);
        v3_sub(b, &m->vertices[3 * (size_t)f[1]], r);
        v3_sub(d, &m->vertices[3 * (size_t)f[2]], r);
        v3_cross(bd, b, d);
        double w = v3_dot(a, bd); /* 6 x tetra volume; its centroid relative to r is (a+b+d)/4 */
        v6 += w;
        for (int k = 0; k < 3; k++) s[k] += w * (a[k] + b[k] + d[k]);
    }
    if (v6 != 0.0)
        for (int k = 0; k < 3; k++) c[k] = r[k] + s[k] / (4.0 * v6);
    else
        v3_copy(c, r);
    return v6 / 6.0;
}

/* symmetric 3x3 from the 6-vector (tensor entries) */
static void sym_from6(double A[9], const double I[6]) {
    A[0] = I[0]; A[4] = I[1]; A[8] = I[2];
    A[1] = A[3] = I[3];
    A[2] = A[6] = I[4];
    A[5] = A[7] = I[5];
}

/* eigenvalues of a symmetric 3x3, ascending (closed-form trigonometric method) */
static void sym3_eigenvalues(const double A[9], double e[3]) {
    double p1 = A[1] * A[1] + A[2] * A[2] + A[5] * A[5];
    double q = (A[0] + A[4] + A[8]) / 3.0;
    if (p1 == 0.0) {
        e[0] = A[0]; e[1] = A[4]; e[2] = A[8];
    } else {
        double p2 = (A[0] - q) * (A[0] - q) + (A[4] - q) * (A[4] - q) + (A[8] - q) * (A[8] - q) + 2.0 * p1;
        double p = sqrt(p2 / 6.0);
        double B[9];
        for (int k = 0; k < 9; k++) B[k] = (A[k] - (k % 4 == 0 ? q : 0.0)) / p;
        double detB = B[0] * (B[4] * B[8] - B[5] * B[7]) - B[1] * (B[3] * B[8] - B[5] * B[6]) +
                      B[2] * (B[3] * B[7] - B[4] * B[6]);
        double rr = fmax(-1.0, fmin(1.0, detB / 2.0));
        double phi = acos(rr) / 3.0;
        e[2] = q + 2.0 * p * cos(phi);
        e[0] = q + 2.0 * p * cos(phi + 2.0 * ELBOW_PI / 3.0);
        e[1] = 3.0 * q - e[0] - e[2];
    }
    /* sort ascending */
    for (int i = 0; i < 2; i++)
        for (int j = i + 1; j < 3; j++)
            if (e[j] < e[i]) { double t = e[i]; e[i] = e[j]; e[j] = t; }
}

void massprops_principal(const MassProps *p, double moments[3]) {
    double A[9];
    sym_from6(A, p->inertia);
    sym3_eigenvalues(A, moments);
}

/* checks that p is a physical rigid body; returns 0 or writes why into err */
static int check_physical(const MassProps *p, char *err, size_t errsz) {
    if (!(isfinite(p->mass) && p->mass > 0.0))
        return elbow_seterr(err, errsz, "mass %.6g kg is not positive (mesh inverted or not closed?)", p->mass);
    for (int k = 0; k < 6; k++)
        if (!isfinite(p->inertia[k])) return elbow_seterr(err, errsz, "inertia is not finite");
    double e[3];
    massprops_principal(p, e);
    if (!(e[0] > 0.0))
        return elbow_seterr(err, errsz, "inertia is not positive definite (principal moments %.6g %.6g %.6g kg m^2)",
                      e[0], e[1], e[2]);
    if (!(e[0] + e[1] >= e[2] * (1.0 - MASSPROPS_TRIANGLE_REL)))
        return elbow_seterr(err, errsz,
                      "principal moments %.6g %.6g %.6g kg m^2 violate the triangle inequality I1 + I2 >= I3",
                      e[0], e[1], e[2]);
    dMass dm;
    massprops_to_dmass(p, &dm);
    if (!dMassCheck(&dm)) return elbow_seterr(err, errsz, "ODE dMassCheck rejects the mass parameters");
    return 0;
}

int massprops_from_mesh(const Mesh *m, double density, MassProps *out, char *err, size_t errsz) {
    if (err && errsz) err[0] = '\0';
    if (!out) return elbow_seterr(err, errsz, "massprops: no output given");
    memset(out, 0, sizeof *out);
    if (!(isfinite(density) && density > 0.0))
        return elbow_seterr(err, errsz, "massprops: density must be finite and > 0 (got %g kg/m^3)", density);
    if (!m || !m->vertices || !m->indices || m->nvertices <= 0 || m->ntriangles <= 0)
        return elbow_seterr(err, errsz, "massprops: mesh is empty");

    double c[3];
    double vol = mesh_volume_centroid(m, c);
    if (!(vol > 0.0))
        return elbow_seterr(err, errsz, "massprops: mesh volume %.6g m^3 is not positive (inverted or open mesh)", vol);

    size_t nv = (size_t)m->nvertices;
    double *shifted = malloc(nv * 3 * sizeof *shifted);
    if (!shifted) return elbow_seterr(err, errsz, "massprops: out of memory (%zu vertices)", nv);
    for (size_t i = 0; i < nv; i++) v3_sub(&shifted[3 * i], &m->vertices[3 * i], c);

    /* ODE keeps pointers to shifted/indices: destroy geom and data before freeing them */
    dTriMeshDataID data = dGeomTriMeshDataCreate();
    dGeomTriMeshDataBuildDouble(data, shifted, 3 * (int)sizeof(double), (int)nv, m->indices, 3 * m->ntriangles,
                                3 * (int)sizeof(dTriIndex));
    dGeomID geom = dCreateTriMesh(0, data, NULL, NULL, NULL); /* no space, identity transform */
    dMass dm;
    dMassSetZero(&dm);
    dMassSetTrimesh(&dm, density, geom);
    dGeomDestroy(geom);
    dGeomTriMeshDataDestroy(data);
    free(shifted);

    /* residual COM c2 (~1e-17 m): ODE reports I_com + 2 P(c2); translate, then subtract P once more */
    double c2[3] = {dm.c[0], dm.c[1], dm.c[2]};
    dMassTranslate(&dm, -c2[0], -c2[1], -c2[2]);
    double c2sq = v3_dot(c2, c2);
    for (int i = 0; i < 3; i++)
        for (int j = 0; j < 3; j++) dm.I[4 * i + j] -= dm.mass * ((i == j ? c2sq : 0.0) - c2[i] * c2[j]);

    out->mass = dm.mass;
    for (int k = 0; k < 3; k++) out->com[k] = c[k] + c2[k];
    out->inertia[0] = dm.I[0];
    out->inertia[1] = dm.I[5];
    out->inertia[2] = dm.I[10];
    out->inertia[3] = dm.I[1];
    out->inertia[4] = dm.I[2];
    out->inertia[5] = dm.I[6];

    if (check_physical(out, err, errsz)) {
        char why[256];
        snprintf(why, sizeof why, "%s", err ? err : "");
        memset(out, 0, sizeof *out);
        return elbow_seterr(err, errsz, "massprops: %s", why);
    }
    return 0;
}

int massprops_from_mesh_mass(const Mesh *m, double mass, MassProps *out, char *err, size_t errsz) {
    if (err && errsz) err[0] = '\0';
    if (!out) return elbow_seterr(err, errsz, "massprops: no output given");
    memset(out, 0, sizeof *out);
    if (!(isfinite(mass) && mass > 0.0))
        return elbow_seterr(err, errsz, "massprops: mass must be finite and > 0 (got %g kg)", mass);
    if (!m || !m->vertices || !m->indices || m->nvertices <= 0 || m->ntriangles <= 0)
        return elbow_seterr(err, errsz, "massprops: mesh is empty");
    double c[3];
    double vol = mesh_volume_centroid(m, c); /* the same sum as mesh_signed_volume (mesh.c) */
    if (!(vol > 0.0))
        return elbow_seterr(err, errsz, "massprops: mesh volume %.6g m^3 is not positive (inverted or open mesh)", vol);
    if (massprops_from_mesh(m, mass / vol, out, err, errsz)) return 1;
    /* make the total exact (ODE's volume differs from ours by rounding) */
    double s = mass / out->mass;
    out->mass = mass;
    for (int k = 0; k < 6; k++) out->inertia[k] *= s;
    return 0;
}

void massprops_add(MassProps *acc, const MassProps *other) {
    double M = acc->mass + other->mass;
    if (!(M > 0.0)) return;
    double com[3];
    for (int k = 0; k < 3; k++) com[k] = (acc->mass * acc->com[k] + other->mass * other->com[k]) / M;
    const MassProps *parts[2] = {acc, other};
    double I[6] = {0, 0, 0, 0, 0, 0};
    for (int p = 0; p < 2; p++) {
        double d[3], mp = parts[p]->mass;
        v3_sub(d, parts[p]->com, com);
        I[0] += parts[p]->inertia[0] + mp * (d[1] * d[1] + d[2] * d[2]);
        I[1] += parts[p]->inertia[1] + mp * (d[2] * d[2] + d[0] * d[0]);
        I[2] += parts[p]->inertia[2] + mp * (d[0] * d[0] + d[1] * d[1]);
        I[3] += parts[p]->inertia[3] - mp * d[0] * d[1];
        I[4] += parts[p]->inertia[4] - mp * d[0] * d[2];
        I[5] += parts[p]->inertia[5] - mp * d[1] * d[2];
    }
    acc->mass = M;
    v3_copy(acc->com, com);
    for (int k = 0; k < 6; k++) acc->inertia[k] = I[k];
}

void massprops_to_dmass(const MassProps *p, struct dMass *out) {
    dMassSetParameters(out, p->mass, 0, 0, 0, p->inertia[0], p->inertia[1], p->inertia[2], p->inertia[3],
                       p->inertia[4], p->inertia[5]);
}
