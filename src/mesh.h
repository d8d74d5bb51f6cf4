/* mesh: triangle meshes loaded through assimp, placed in a body frame, and checked as solids.
 *
 * This is the only module that includes assimp headers. mesh_load() copies what it needs
 * into arrays owned by the Mesh and releases the aiScene at once; the Mesh owns them until
 * mesh_free(). ODE trimesh data built from these arrays keeps the pointers (it does not
 * copy), so a Mesh must outlive every dTriMeshDataID made from it.
 *
 * Units: metres after placement. Winding: counter-clockwise seen from outside (outward
 * normals), the convention of dMassSetTrimesh and of OpenGL front faces. */
#ifndef ELBOW_MESH_H
#define ELBOW_MESH_H

#include <stddef.h>
#include <stdint.h>

typedef struct {
    double *vertices;      /* [nvertices*3] positions in the body frame [m], after scale and placement */
    double *normals;       /* [nvertices*3] unit smooth vertex normals (area-weighted), for rendering */
    uint32_t *indices;     /* [ntriangles*3] counter-clockwise triangles (dTriIndex-compatible) */
    int nvertices, ntriangles;
    double bbox_min[3], bbox_max[3]; /* [m] */
} Mesh;

typedef struct {
    double scale;           /* file units -> metres, e.g. 0.001 for mm */
    double translation[3];  /* [m] */
    double rotation_deg[3]; /* body-fixed X-Y-Z, R = Rx Ry Rz (m3_from_xyz_body) */
} MeshPlacement;

/* mesh files larger than this are refused before they are read */
#define MESH_MAX_BYTES (1LL << 30)

/* identity placement: scale 1, no translation, no rotation */
MeshPlacement mesh_placement_default(void);

/* Loads any format assimp reads (Triangulate | JoinIdenticalVertices | PreTransformVertices |
 * SortByPType), applies v' = R*(scale*v) + t, copies into owned arrays and releases the
 * aiScene. placement may be NULL (identity). Only triangle faces are kept (points and lines
 * are dropped); several meshes in one file are concatenated. Vertices at exactly the same
 * position are welded across meshes and across normal/UV seams (an STL file has no shared
 * vertices at all), and unreferenced vertices are dropped, so topology checks see one
 * vertex per position. Only a regular file is read (a FIFO, device or directory is refused
 * without blocking), once, into memory; every count in its header (binary STL triangles,
 * PLY elements, OFF vertices and faces) is checked against the file's size before assimp
 * sees it, and assimp reads that buffer and opens no other file (an OBJ's mtllib is
 * ignored: materials are not used). Returns 0 on success; otherwise non-zero, *out zeroed, and a message
 * in err naming the file and what is wrong (missing/unreadable, unsupported format with
 * assimp's message, no meshes/no triangles, bad placement). */
int mesh_load(const char *path, const MeshPlacement *placement, Mesh *out, char *err, size_t errsz);

/* what is wrong with a mesh as a solid (mesh_defects); all zero (and closed = 1) for a valid
 * closed solid. Counts are of edges and triangles after welding. */
typedef struct {
    size_t boundary_edges;      /* edges used by one triangle: holes ("open") */
    size_t nonmanifold_edges;   /* edges used by more than two triangles */
    size_t winding_edges;       /* edges used twice in the same direction */
    size_t duplicate_triangles; /* triangles on the same three vertices as another (a doubled shell) */
    size_t degenerate;          /* zero-area triangles */
    size_t first_degenerate;    /* index of the first of them */
    size_t shells;              /* connected pieces (not a defect: a hand may be several bones) */
    int closed;                 /* every edge used by exactly two triangles in opposite directions */
    int zero_volume, inverted;  /* closed but of ~0 or negative volume */
    double signed_volume;       /* [m^3] divergence theorem (meaningful only when closed) */
} MeshDefects;

/* counts every defect of m (O(n log n)); 0, or non-zero with a message when the mesh is empty,
 * has an index out of range, or memory runs out */
int mesh_defects(const Mesh *m, MeshDefects *d, char *err, size_t errsz);
/* nonzero when d makes the mesh unusable for mass properties (anything but shells) */
int mesh_defects_any(const MeshDefects *d);
/* "open: 29 boundary edge(s) ...; non-manifold: 3 edge(s) ..." ("" when none) */
void mesh_defects_text(const MeshDefects *d, char *out, size_t outsz);

/* Topology/geometry check of a closed solid: every edge shared by exactly two triangles in
 * opposite directions (boundary edges -> "open"; an edge used twice in the same direction ->
 * "inconsistent winding"; more than two uses -> "non-manifold"), no degenerate (zero-area)
 * triangles, positive signed volume (negative -> "inverted: normals point inward", ~0 ->
 * "zero volume"). Returns 0 if the mesh is a valid closed solid, else non-zero with every
 * problem found and its count in err. O(n log n) in the triangle count. */
int mesh_check_solid(const Mesh *m, char *err, size_t errsz);

/* signed volume [m^3] by the divergence theorem; positive for outward (CCW) winding */
double mesh_signed_volume(const Mesh *m);

/* releases the arrays and zeroes *m; safe on a zeroed or already freed Mesh */
void mesh_free(Mesh *m);

#endif
