/* ElbowModel: the constant description of a scene, filled by scene_load() from YAML and
 * never changed while a simulation runs (MuJoCo's mjModel).
 *
 * Frames and units. SI throughout (m, kg, s, N, rad); the scene file writes angles in
 * degrees and scene.c converts them. Every body, point and landmark is given in the
 * REFERENCE FRAME: the frame the meshes are drawn in, with the arm in anatomical position
 * (humerus vertical, elbow extended, forearm supinated): x anterior, y superior, z lateral
 * (right arm), origin on the flexion axis. `humerus_pose` places that frame in the world.
 *
 *                y (superior)
 *                |      humerus
 *                |
 *     trochlea T-+-C capitulum     flexion axis = T->C (about +z): flexion > 0 swings the
 *                |                 forearm anteriorly (+x) from full extension
 *      ulna  |   |   | radius      pronation axis = C->U reversed (U->C, proximal): pronation
 *            U---+---+ (DRUJ)      > 0 carries the distal radius from lateral to anterior
 */
#ifndef ELBOW_MODEL_H
#define ELBOW_MODEL_H

#include "errors.h"
#include "mesh.h"
#include "massprops.h"
#include "muscle.h"
#include "muscle_law.h"
#include "wrap.h"

#define ELBOW_NAME_MAX 64
#define ELBOW_PATH_MAX 1024
#define ELBOW_MAX_BODIES 16
#define ELBOW_MAX_LOADS 32
#define ELBOW_MAX_PATH_POINTS 16
#define ELBOW_MAX_WARNINGS 64
#define ELBOW_MAX_LANDMARKS 32

/* how a mesh file's axes are meant (3D Slicer writes LPS by default since 4.11; RAS = its
 * older default): only used to convert a landmarks file noting the other system */
typedef enum { MESH_COORDS_LPS = 0, MESH_COORDS_RAS } MeshCoordinates;
#define MESH_COORDINATES_COUNT 2
extern const char *const mesh_coordinates_names[MESH_COORDINATES_COUNT]; /* lps, ras */

/* an anatomical landmark of a body: a named point picked on its mesh */
typedef struct {
    char name[ELBOW_NAME_MAX];   /* from the landmark vocabulary (landmark_names) */
    double file_point[3];        /* [mesh file units] the mesh file's own frame, as given
                                    (a Slicer file's point converted to mesh_coordinates) */
    double point[3];             /* [m] reference frame: the body's mesh placement applied */
    char where[160];             /* "file:line:col" it was given at, for messages */
} LandmarkDef;

/* the landmark names a body may use, with the bone each belongs to ("humerus", "ulna",
 * "radius"), NULL-terminated */
extern const char *const landmark_names[];
extern const char *const landmark_bones[];
/* index into landmark_names, or -1 */
int model_landmark_index(const char *name);

typedef enum {
    MASS_FROM_DENSITY = 0, /* mesh volume x density (dMassSetTrimesh) */
    MASS_FROM_MESH_SCALED, /* mesh shape, scaled to a given total mass */
    MASS_EXPLICIT          /* mass, centre of mass and inertia given in the scene */
} MassSource;

/* which surface mesh-based mass properties integrate over */
typedef enum {
    MASS_MESH_SURFACE = 0, /* the mesh itself (must be a closed solid) */
    MASS_MESH_HULL         /* its convex hull (Qhull): any mesh, the solid that encloses it */
} MassMesh;
#define MASS_MESH_COUNT 2
extern const char *const mass_mesh_names[MASS_MESH_COUNT]; /* mesh, convex_hull */

typedef struct {
    char name[ELBOW_NAME_MAX];        /* unique body name */
    char mesh_path[ELBOW_PATH_MAX];   /* resolved mesh file path ("" = no mesh) */
    MeshPlacement placement;          /* mesh file units and pose -> reference frame */
    MassSource mass_source;           /* where the mass properties come from */
    MassMesh mass_from;               /* mesh-based mass: the mesh or its convex hull */
    double density;                   /* [kg/m^3]   MASS_FROM_DENSITY */
    double mass;                      /* [kg]       MASS_FROM_MESH_SCALED and MASS_EXPLICIT */
    double com[3];                    /* [m]        MASS_EXPLICIT: reference frame */
    double inertia[6];                /* [kg m^2]   MASS_EXPLICIT: about com, Ixx Iyy Izz Ixy Ixz Iyz */
    int weld_to;                      /* index of the body this one is rigidly part of, -1 none */
    double color[3];                  /* render colour, 0..1 */
    char where[ELBOW_PATH_MAX + 32];  /* "file:line:col" of its key in the scene, for messages */
    int mesh_coordinates;             /* MeshCoordinates of the mesh file (landmark files only) */
    int nlandmarks;
    LandmarkDef landmarks[ELBOW_MAX_LANDMARKS]; /* anatomical landmarks, in the order given */
} BodyDef;

typedef enum {
    HUMEROULNAR_BALL_AMOTOR = 0, /* paper: ball at the trochlea + angular motor holding the
                                    ulna's axial rotation (eq. 6) */
    HUMEROULNAR_HINGE            /* equivalent alternative: hinge about T->C; the radius then
                                    pivots on the ulna (see sim.c for why) */
} HumeroulnarKind;

/* the elbow mechanism: which bodies play which role, and where the joint centres are */
typedef struct {
    int humerus, ulna, radius;       /* body indices */
    HumeroulnarKind humeroulnar;     /* humeroulnar joint formulation */
    double trochlea[3];              /* [m] trochlea centre: humeroulnar ball (reference frame) */
    double capitulum[3];             /* [m] capitulum centre: humeroradial ball */
    double druj[3];                  /* [m] distal radioulnar joint centre (ulnar head) */
    double mesh_pronation;           /* [rad] pronation of the radius as the meshes are drawn */
    double flexion_min, flexion_max;     /* [rad] physiological limits */
    double pronation_min, pronation_max; /* [rad] */
    double flexion_damping;          /* [N m s/rad] viscous joint damping, 0 = none */
    double pronation_damping;        /* [N m s/rad] */
    char damping_where[2][ELBOW_PATH_MAX + 32]; /* "file:line:col" of flexion_damping and
                                                   pronation_damping in the scene ("" = default) */
    double humerus_translation[3];   /* [m] world position of the reference-frame origin */
    double humerus_rotation[9];      /* world <- reference rotation (row-major) */
} ElbowDef;

typedef enum { LOAD_CONSTANT = 0, LOAD_STEP, LOAD_RAMP, LOAD_TABLE } LoadProfile;

/* an external force at a point on a body, given in the world frame */
typedef struct {
    char name[ELBOW_NAME_MAX];
    int body;                  /* body index */
    double point[3];           /* [m] application point, reference frame */
    double force[3];           /* [N] world frame: full value (constant/step/ramp) */
    LoadProfile profile;
    double start, end;         /* [s] active in [start, end); step: 0 before start */
    double ramp_time;          /* [s] ramp: rises linearly from 0 to force over this time */
    int ntable;                /* table rows */
    double *table;             /* [ntable*4] t, fx, fy, fz; linear interpolation, held flat
                                  outside; owned */
} LoadDef;

typedef struct {
    double duration;           /* [s] simulated time */
    double timestep;           /* [s] fixed step */
    double gravity[3];         /* [m/s^2] world frame */
    double initial_flexion;    /* [rad] */
    double initial_pronation;  /* [rad] */
    double initial_flexion_velocity;   /* [rad/s] */
    double initial_pronation_velocity; /* [rad/s] */
    int initial_settled;               /* 1 = neurons and muscles start in the steady state of the
                                          inputs at t = 0 (sim_create) */
    int lock_flexion;          /* 1 = flexion held at lock_flexion_value */
    double lock_flexion_value; /* [rad] */
    int lock_pronation;
    double lock_pronation_value; /* [rad] */
    double erp, cfm;           /* ODE constraint error reduction and mixing */
} ExperimentDef;

/* ----------------------------------------------------------------- muscles --- */

typedef enum { COORD_FLEXION = 0, COORD_PRONATION = 1 } Coordinate;

/* one point of a muscle path, fixed on a body */
typedef struct {
    int body;                  /* body index */
    double point[3];           /* [m] reference frame */
    int conditional;           /* 1 = part of the path only while the coordinate is in range */
    Coordinate coordinate;     /* the coordinate a conditional point depends on */
    double range_min, range_max; /* [rad] */
} PathPointDef;

/* wrap surfaces (cylinder, sphere): WrapDef in wrap.h, pure geometry in wrap.c */

typedef struct MuscleDef {
    char name[ELBOW_NAME_MAX];
    MuscleLaw law;                 /* index into the muscle-law registry (muscle_law.h) */
    /* the parameters of every law, one field per law named by its scene block
     * (LinearHillParams linear_hill; HillFlvParams hill_flv; DeGrooteParams degroote; ...):
     * all are read, so muscle_defaults may set a law's block before a muscle picks the law */
    MUSCLE_LAW_PARAMS_FIELDS
    int npoints;
    PathPointDef points[ELBOW_MAX_PATH_POINTS]; /* origin, via points, insertion */
    int nwraps;
    WrapDef wraps[2];              /* wrap surfaces on the path segments (wrap.h) */
    int neuron;                    /* driving neuron index, -1 = none */
    double excitation;             /* excitation-driven law (hill-flv, degroote) without neuron:
                                      constant excitation 0..1 */
    double neuron_zero_mV;         /* excitation-driven law from a neuron: membrane potential of
                                      excitation 0 [mV] */
    double neuron_full_mV;         /* ... and of excitation 1 [mV]; linear in between, clamped */
    double color[3];               /* render colour when relaxed (activation colours override) */
    double slack_pose[2];          /* [rad] flexion, pronation at which tendon_slack_length: auto
                                      puts the fibre at its optimal length */
} MuscleDef;

typedef struct {
    char name[ELBOW_NAME_MAX];
    NeuronParams params;           /* AnimatLab non-spiking integrate-and-fire */
} NeuronDef;

/* current injected into a neuron: amplitude [nA] in [start, end), with an optional ramp
 * or a table of (t [s], I [nA]) */
typedef struct {
    char name[ELBOW_NAME_MAX];
    int neuron;                    /* neuron index */
    double start, end;             /* [s] */
    double amplitude;              /* [nA] */
    LoadProfile profile;           /* constant, step (same as constant), ramp, table */
    double ramp_time;              /* [s] */
    int ntable;
    double *table;                 /* [ntable*2] t, I; owned */
} StimulusDef;

/* ------------------------------------------------------------------ render --- */

typedef enum { VIEW_FRONT = 0, VIEW_SIDE, VIEW_TOP, VIEW_FOLLOW, VIEW_CUSTOM } CameraView;
/* how named views (front, side, top) frame the arm: its whole range of motion (a fixed camera),
 * or the pose of each frame (the arm fills every frame; the camera moves) */
typedef enum { FRAMING_RANGE = 0, FRAMING_POSE } Framing;

typedef struct {
    int enabled;               /* write PNG frames (also --frames) */
    int width, height;         /* [px] */
    double fps;                /* frames per simulated second */
    CameraView view;           /* named view, or custom eye/target/up */
    Framing framing;           /* named views: range of motion or each frame's pose */
    double eye[3], target[3], up[3]; /* [m] world, VIEW_CUSTOM */
    double fov_deg;            /* vertical field of view [deg] */
    double distance;           /* [m] camera distance for named views */
    double background[3];      /* 0..1 */
    int draw_muscles, draw_loads, draw_axes, draw_grid, draw_overlay;
    int draw_wraps, draw_points, draw_joints; /* wrap surfaces, muscle path points, joint centres */
    int muscle_width_by_force; /* tube radius grows with tension */
    double muscle_radius;      /* [m] muscle tube radius (at zero tension with muscle_width_by_force) */
    int antialias;             /* supersampling factor per axis: 1 = off, 2 = 2x2 samples per pixel */
    int video;                 /* assemble frames.mp4 with ffmpeg (also --video) */
} RenderDef;

/* the time-series files a run writes (output.format, --format): timeseries.csv,
 * timeseries.h5 (HDF5) and timeseries.sto (OpenSim storage) */
typedef enum { OUTPUT_FORMAT_CSV = 0, OUTPUT_FORMAT_HDF5, OUTPUT_FORMAT_STO, OUTPUT_FORMAT_COUNT } OutputFormatKind;
extern const char *const output_format_names[OUTPUT_FORMAT_COUNT]; /* csv, hdf5, sto */
#define OUTPUT_FORMAT_BIT(f) (1u << (unsigned)(f))

typedef struct {
    char root[ELBOW_PATH_MAX]; /* output root folder ("out") */
    char name[ELBOW_NAME_MAX]; /* run folder name under root (default: scene file stem) */
    int record_every;          /* write a CSV row every N steps */
    unsigned formats;          /* output.format: bit (1u << OutputFormatKind) per time-series file */
} OutputDef;

/* A parameter sweep (a design of runs): the scene runs once per design row, with each swept
 * key set to that row's value. The scene states the design; sweep.c expands it into rows
 * (sweep_design_build) and writes them to design.csv before anything runs. */
#define ELBOW_MAX_SWEEP_KEYS 16        /* keys of one design */
#define ELBOW_MAX_SWEEP_VALUES 10000   /* values listed for one key */
#define ELBOW_MAX_SWEEP_RUNS 100000    /* rows of one design */
#define ELBOW_SWEEP_VALUE_MAX 256      /* YAML text of one value */

typedef enum {
    SWEEP_GRID = 0, /* every combination of the keys' values (the first key varies slowest) */
    SWEEP_ZIP,      /* the i-th value of every key together; all lists equally long */
    SWEEP_RANDOM,   /* `count` independent uniform samples within each key's range */
    SWEEP_LHS       /* Latin hypercube: `count` samples, one in each of `count` equal strata per key */
} SweepDesignKind;
#define SWEEP_DESIGN_COUNT 4
extern const char *const sweep_design_names[SWEEP_DESIGN_COUNT]; /* grid, zip, random, lhs */

typedef struct {
    char key[256];                 /* dotted scene key, e.g. experiment.loads.weight.weight_kg */
    int line, col;                 /* where the key was named, for messages */
    char values_file[ELBOW_PATH_MAX]; /* file its values (or range) came from */
    int nvalues;                   /* grid/zip: listed values (0 for a range) */
    char (*values)[ELBOW_SWEEP_VALUE_MAX]; /* [nvalues] YAML text of each value (owned) */
    int *value_line, *value_col;   /* [nvalues] line:col of each value (owned) */
    int has_range;                 /* random/lhs: sampled uniformly in [lo, hi] */
    double lo, hi;                 /* range, in the key's scene unit */
    int integer;                   /* random/lhs: samples rounded to whole numbers */
} SweepKeyDef;

typedef struct {
    int nkeys;                     /* 0 = no sweep */
    SweepDesignKind design;
    SweepKeyDef keys[ELBOW_MAX_SWEEP_KEYS];
    int count;                     /* random/lhs: rows */
    int seed;                      /* random/lhs: generator seed (GSL mt19937) */
    char file[ELBOW_PATH_MAX];     /* file the sweep: block came from */
    int line, col;                 /* of the sweep: block */
    int short_form;                /* given as key: with values: (messages say sweep.values[i]) */
} SweepDef;

/* ------------------------------------------------------------ enum names --- */
/* How scene files spell each enum (index = enum value). The only copy: the schema
 * (scene_schema.c), the writer, render, plot and run messages all use these. */
#define HUMEROULNAR_COUNT 2
#define LOAD_PROFILE_COUNT 4
#define COORDINATE_COUNT 2
#define CAMERA_VIEW_COUNT 5
#define FRAMING_COUNT 2
extern const char *const humeroulnar_names[HUMEROULNAR_COUNT];   /* ball_amotor, hinge */
extern const char *const load_profile_names[LOAD_PROFILE_COUNT]; /* constant, step, ramp, table */
/* muscle_law_names: muscle_law.h (generated from the list of laws) */
extern const char *const coordinate_names[COORDINATE_COUNT];     /* flexion, pronation */
extern const char *const camera_view_names[CAMERA_VIEW_COUNT];   /* front, side, top, follow, custom */
extern const char *const framing_names[FRAMING_COUNT];           /* range, pose */
/* the name of a coordinate ("flexion", "pronation"; "?" out of range) */
const char *coordinate_name(Coordinate c);
/* why a custom camera cannot be used (NULL = it can): eye at the target, up zero or along
 * the view; *key names the render.camera key at fault ("eye", "up"). The scene reader and
 * render_check_def both apply it. */
const char *model_camera_problem(const RenderDef *r, const char **key);
/* index of `name` in names[0..n), or -1 */
int model_enum_index(const char *const *names, int n, const char *name);

/* thresholds of the misplacement and plausibility checks (model_check.h, model_report.h);
 * each is a warning, never an error */
typedef struct {
    double body_mass;          /* [kg] the subject's body mass, for the segment-mass check */
    double point_to_bone;      /* [m] an origin or insertion farther than this from its bone's surface */
    double via_to_bone;        /* [m] a via point farther than this (via points may guide a path
                                  over soft tissue, e.g. the triceps over the distal humerus) */
    double wrap_to_bone;       /* [m] a wrap surface farther than this from its bone's surface */
    double joint_to_bone;      /* [m] a joint centre farther than this from a bone it joins */
    double pronation_tolerance; /* [rad] measured vs declared mesh_pronation_deg */
} CheckDef;

typedef struct ElbowModel {
    char scene_path[ELBOW_PATH_MAX]; /* the scene file given by the user */
    int nbodies;
    BodyDef bodies[ELBOW_MAX_BODIES];
    ElbowDef elbow;
    int nloads;
    LoadDef loads[ELBOW_MAX_LOADS];
    ExperimentDef experiment;
    OutputDef output;
    RenderDef render;
    SweepDef sweep;
    int nmuscles;
    MuscleDef *muscles;                /* [nmuscles], owned */
    int nneurons;
    NeuronDef *neurons;                /* [nneurons], owned */
    int nstimuli;
    StimulusDef *stimuli;              /* [nstimuli], owned */
    CheckDef checks;                   /* model.body_mass_kg and model.checks */
    /* derived by model_finalize() / model_derive() (not in the scene file) */
    Mesh meshes[ELBOW_MAX_BODIES];     /* loaded meshes, reference frame (drawn; may be open) */
    MeshDefects mesh_defects[ELBOW_MAX_BODIES]; /* what each mesh lacks as a closed solid */
    Mesh hulls[ELBOW_MAX_BODIES];      /* convex hull of a mass_from: convex_hull body's mesh, the
                                          surface its mass comes from (empty otherwise) */
    MassProps mass[ELBOW_MAX_BODIES];  /* per body incl. welded children (0 for welded ones) */
    MassProps own_mass[ELBOW_MAX_BODIES]; /* per body alone */
    double flexion_axis[3];            /* unit T->C, reference frame */
    double pronation_axis[3];          /* unit U->C, reference frame */
    double flexion_inertia;            /* [kg m^2] forearm (ulna, radius, welded) about the flexion
                                          axis, at the reference pose */
    double pronation_inertia;          /* [kg m^2] radius (and welded) about the pronation axis */
    double ulna_axis[3];               /* unit, reference frame: the ulna's long axis (T->U) made
                                          perpendicular to the flexion axis (the axis eq. 6 holds) */
    double radius_ref_dir[3];          /* unit, reference frame: the flexion axis made perpendicular
                                          to the pronation axis (pronation's zero direction) */
    double flexion_mid, pronation_mid; /* [rad] middle of the limits (or the lock): the pose the
                                          joints are made in; measured angles lie within 180 deg of it */
    /* (body centres of mass: mass[root].com; a linear-hill muscle's rest length defaults to its
     * initial path length in the law's init, muscle_law_class.h, which gets that length) */
    int nwarnings;                     /* implausible but legal input, printed by the CLI */
    char warnings[ELBOW_MAX_WARNINGS][512];
} ElbowModel;

/* an empty model with every scene key at its schema default (src/scene_schema.c) */
void model_init(ElbowModel *m);
/* computes mass properties (from the meshes already in m->meshes, or the explicit ones),
 * adds welded bodies to their roots, derives the axes and checks the mechanism. A model whose
 * bodies all have explicit mass needs no meshes: this is all it needs before sim_create.
 * Mesh-based mass goes through ODE: dInitODE2 must have been called. model_finalize
 * (model_meshes.h, io layer) loads the meshes first and then calls this. */
int model_derive(ElbowModel *m, ElbowError *err);
/* appends a printf-formatted warning (implausible but legal input); dropped past
 * ELBOW_MAX_WARNINGS */
void model_add_warning(ElbowModel *m, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;
void model_free(ElbowModel *m);
int model_find_body(const ElbowModel *m, const char *name);
/* the params of law `law` (any registered law, see muscle_law.h) inside a muscle definition,
 * NULL when out of range */
const void *model_law_params(const MuscleDef *md, int law);
void *model_law_params_mut(MuscleDef *md, int law);
/* default muscle definition from the schema: linear-hill with the paper's constants, no neuron */
MuscleDef model_default_muscle(void);
int model_find_muscle(const ElbowModel *m, const char *name);
/* the body a welded body moves with (itself if not welded) */
static inline int model_body_root(const ElbowModel *m, int body) {
    while (body >= 0 && m->bodies[body].weld_to >= 0) body = m->bodies[body].weld_to;
    return body;
}

#endif
