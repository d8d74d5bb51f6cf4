/* SimState: everything that changes while a scene runs (MuJoCo's mjData; STYLE.md 1, 4),
 * built from a constant ElbowModel. ODE objects are state and live here.
 *
 * The step is staged (sim_step): stimuli -> neurons -> muscle geometry -> muscle force ->
 * apply forces (muscles, loads, joint damping) -> dWorldStep -> measure (coordinates,
 * constraint residuals, energy) -> fault check. Fields below are grouped by the stage that
 * writes them; readers (output, renderer, tests) only read them.
 *
 * Body poses. Every body's points are given in the common reference frame (the meshes'
 * frame, see model.h). A body's pose is the rigid motion (R, t) taking its reference-frame
 * points to the world: x = R p + t. At the mesh pose, R and t are the humerus placement. */
#ifndef ELBOW_SIM_H
#define ELBOW_SIM_H

#include <ode/ode.h>

#include "model.h"

typedef struct SimState {
    const ElbowModel *model;         /* borrowed; must outlive the state */

    /* ODE objects (built by sim_create, destroyed by sim_destroy) */
    dWorldID world;
    dBodyID body[ELBOW_MAX_BODIES];  /* NULL for welded bodies (they move with their root) */
    dJointID joint_humeroulnar;      /* ball (ball_amotor) or hinge */
    dJointID joint_ulna_axial;       /* ball_amotor: Euler AMotor ulna/humerus, eq. (6) + flexion stops */
    dJointID joint_humeroradial;     /* ball_amotor: ball at the capitulum */
    dJointID joint_radioulnar;       /* ball_amotor: ball at the DRUJ; hinge: pivot hinge radius/ulna */
    dJointID joint_pronation_limit;  /* ball_amotor: Euler AMotor radius/ulna, pronation stops */
    dJointFeedback feedback[3];      /* forces of the joints that hold the forearm on the humerus */
    double body_com[ELBOW_MAX_BODIES][3]; /* [m] centre of mass of the body's root, reference frame */
    double ulna_axis[3];             /* unit, reference frame: ulna long axis (T->U) made perpendicular to the flexion axis */
    double radius_ref_dir[3];        /* unit, reference frame: perpendicular to the pronation axis */

    /* time: written by sim_step */
    double time;                     /* [s] */
    long step;                       /* steps taken */

    /* stage apply: external loads in effect during the last step */
    double load_force[ELBOW_MAX_LOADS][3]; /* [N] world frame */

    /* stage measure: written after dWorldStep */
    double flexion;                  /* [rad] elbow flexion, 0 = full extension */
    double pronation;                /* [rad] forearm pronation, 0 = neutral, > 0 pronated */
    double flexion_rate;             /* [rad/s] */
    double pronation_rate;           /* [rad/s] */
    double forearm_elevation;        /* [rad] angle of the forearm (elbow->wrist) above the horizontal */
    double residual_eq3;             /* [m] humeroradial ball gap |x_radius(C) - x_humerus(C)| */
    double residual_eq4;             /* [m] humeroulnar ball gap |x_ulna(T) - x_humerus(T)| */
    double residual_eq5;             /* [m] distal radioulnar gap |x_radius(U) - x_ulna(U)| */
    double residual_eq6;             /* [rad] ulna rotation about its own long axis (eq. 6) */
    double ulna_varus;               /* [rad] ulna rotation about (flexion x long axis): 0 when the loop closes */
    double kinetic_energy;           /* [J] */
    double potential_energy;         /* [J] gravity, relative to the reference pose */
    double work_in;                  /* [J] work done on the bodies by loads, muscles and damping */

    /* fault detection: written by sim_step */
    int fault;                       /* nonzero once the state became non-finite or exploded */
    char fault_msg[512];             /* when, what, likely cause */
} SimState;

/* builds the ODE world from the model and sets the initial pose; NULL + message on error */
SimState *sim_create(const ElbowModel *m, ElbowError *err);
void sim_destroy(SimState *s);

/* one fixed step of m->experiment.timestep; returns 0, or ELBOW_EXIT_SIM_FAULT */
int sim_step(SimState *s);

/* pose of a body (welded bodies report their root's): x_world = R p_ref + t */
void sim_body_pose(const SimState *s, int body, double R[9], double t[3]);
/* world position of a reference-frame point on a body */
void sim_point_world(const SimState *s, int body, const double p_ref[3], double out[3]);
/* world velocity of a reference-frame point on a body */
void sim_point_velocity(const SimState *s, int body, const double p_ref[3], double out[3]);
/* force stage: adds a world-frame force at a reference-frame point of a body (any body;
 * welded ones pass it to their root; the kinematic humerus ignores it) */
void sim_add_force(SimState *s, int body, const double p_ref[3], const double f_world[3]);
/* reaction of the humerus on the forearm during the last step: total force [N] and its
 * moment about the trochlea centre [N m], world frame (joint feedback of every joint that
 * attaches the ulna or radius to the humerus, stops included) */
void sim_humerus_reaction(const SimState *s, double force[3], double moment_about_trochlea[3]);
/* world-frame axes in the current pose */
void sim_flexion_axis_world(const SimState *s, double out[3]);
void sim_pronation_axis_world(const SimState *s, double out[3]);
/* the load a LoadDef applies at time t [s] */
void sim_load_at(const LoadDef *l, double t, double out[3]);
/* recomputes the measured quantities from the ODE bodies (done by sim_step) */
void sim_measure(SimState *s);
/* places the mechanism at the given coordinates with the given rates (tests, initial pose) */
void sim_set_coordinates(SimState *s, double flexion, double pronation, double flexion_rate,
                         double pronation_rate);

#endif
