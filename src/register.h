/* register: a template model (muscle points, wrap surfaces, joint centres, mass properties)
 * mapped onto the user's bones by a per-bone landmark fit, written as an ordinary scene
 * (`elbowsim register template.yaml --bones my_bones.yaml -o my_elbow.yaml`).
 *
 * Each bone of the bones file is matched to the template body of the same name; its
 * landmarks are paired by name with the template's, and a map template -> user is fitted
 * (landmark_fit.h: similarity by default, affine or thin-plate spline on request). Then:
 *   - muscle path points, load points and centres of mass: mapped by the bone's fit;
 *   - wrap surfaces: centre mapped; cylinder axis mapped by the fit's Jacobian at the centre;
 *     radius times the fit's scale: similarity s; affine / TPS: a cylinder's radius times
 *     sqrt of the area scale of its cross-section (the Jacobian on the plane across the axis,
 *     seen across the mapped axis), a sphere's times cbrt |det J|;
 *   - joint centres: the user's trochlea_centre, capitulum_centre (humerus) and
 *     ulnar_head_centre (ulna) landmarks when given, else the template's centres mapped by the
 *     humerus / ulna fit; the flexion axis is T->C, the pronation axis U->C (model.h);
 *   - mesh_pronation_deg: the template's plus the rotation of the radius about the pronation
 *     axis that its fit implies (a forearm drawn in neutral instead of supinated: +90);
 *   - the reference frame is placed in the world so that the user's humerus hangs as the
 *     template's (the rotation of the humerus' similarity fit undone; no scaling);
 *   - a body the bones file leaves out that is welded to a fitted one (the hand) keeps its
 *     mesh, placed by the similarity part of its root's fit;
 *   - mass properties: the bones file's when given; otherwise the template's mass, its centre
 *     of mass mapped, its inertia rotated by the similarity fit's rotation and scaled by s^2.
 * Muscle-law lengths (optimal fibre and tendon slack lengths, linear-hill's rest length and
 * width; not those left automatic) are scaled by the change of the muscle's straight path
 * through its points as drawn, as OpenSim's Scale tool scales them by the change of the
 * musculotendon length. */
#ifndef ELBOW_REGISTER_H
#define ELBOW_REGISTER_H

#include <stdio.h>

#include "errors.h"
#include "landmark_fit.h"

typedef struct {
    const char *template_path;  /* the template scene (scenes/elbow.yaml) */
    const char *bones_path;     /* the user's bones: bodies with meshes and landmarks */
    const char *out_path;       /* the scene to write */
    FitKind fit;                /* similarity (default), affine, tps */
    int force;                  /* replace out_path if it exists */
    double warn_residual;       /* [m] warn about a landmark residual above this (default 0.005) */
    FILE *report;               /* the fit report (stdout); warnings go to stderr */
} RegisterOptions;

/* 0, or an ELBOW_EXIT_* code with a message (file:line:col for bad input). Writes out_path
 * through a temporary file renamed into place: never a half-written scene. */
int register_scene(const RegisterOptions *o, ElbowError *err);

#endif
