/* law_degroote.c: the De Groote et al. 2016 musculotendon law (pure: no ODE, no allocation, no
 * globals, no I/O).
 *
 * Source: De Groote F, Kinney AL, Rao AV, Fregly BJ, "Evaluation of direct collocation optimal
 * control problem formulations for solving the muscle redundancy problem", Ann Biomed Eng
 * 44(10):2922-2936, 2016 (supplementary material: the curves below), and the authors' code
 * released with it (simtk.org project optcntrlmuscle), which gives the constants to 15 digits;
 * cross-checked with OpenSim opensim-core OpenSim/Actuators/DeGrooteFregly2016Muscle.h and
 * SymPy sympy.physics.biomechanics (curve.py, activation.py), which restate the same paper.
 * Smooth (C-infinity) curves, made for gradient-based optimal control:
 *
 *   active force-length   fL(lm~) = sum_{i=1..3} b1i exp(-0.5 (lm~ - b2i)^2 / (b3i + b4i lm~)^2)   (D.1)
 *       b11 0.814483478343008  b21 1.055033428970575  b31 0.162384573599574  b41 0.063303448465465
 *       b12 0.433004984392647  b22 0.716775413397760  b32 -0.029947116970696 b42 0.200356847296188
 *       b13 0.1                b23 1.0                b33 0.5 sqrt(0.5)      b43 0
 *     (the paper's table rounds these to 0.814, 1.06, 0.162, 0.0633, 0.433, 0.717, -0.0299,
 *     0.200, 0.1, 1, 0.354, 0; fL(1) = 0.99943; the peak is 1.0005 at lm~ = 1.0133)
 *   passive force-length  fPE(lm~) = (exp(kPE (lm~ - 1)/e0) - 1) / (exp(kPE) - 1),  kPE 4, e0 0.6  (D.2)
 *     (fPE(1) = 0, fPE(1 + e0) = 1; negative, above -1/(e^4 - 1) = -0.0187, below lm~ = 1 as
 *     published. OpenSim instead shifts the curve to 0 at lm~ = 0.2.)
 *   force-velocity        fV(v~) = d1 ln(d2 v~ + d3 + sqrt((d2 v~ + d3)^2 + 1)) + d4               (D.3)
 *       d1 -0.318323436899127  d2 -8.149156043475250  d3 -0.374121508647863  d4 0.885644059915004
 *     (paper: -0.318, -8.149, -0.374, 0.886; fV(0) = 1.0021, fV(-1) = 0.0108, fV(1) = 1.7895.
 *     OpenSim re-solves d1, d4 to pass exactly through (-1, 0) and (0, 1).)
 *   tendon force-length   fT(lT~) = c1 exp(kT (lT~ - c2)) - c3,  c1 0.2, c2 0.995, c3 0.25          (D.4)
 *     The paper gives kT = 35 (fT = 1 at a strain of 0.0474); like OpenSim we set kT from the
 *     strain at fT = 1, kT = ln((1 + c3)/c1) / (1 + strain - c2), default strain 0.049
 *     (kT = 33.94, SymPy's published constant). fT(1) = -0.0130: not exactly 0 at slack length.
 *   activation dynamics   da/dt = (e - a) [f / (tau_a (0.5 + 1.5 a)) + (1 - f)(0.5 + 1.5 a)/tau_d],  (D.5)
 *                         f = (1 + tanh(b (e - a)))/2, tau_a 0.015 s, tau_d 0.060 s, b 10
 *     (the smooth form of the Winters/Zajac first-order model: f -> 1 when e > a, 0 when e < a)
 *
 * In the simulator the tendon is rigid and the pennation has constant thickness
 * h = lopt sin(alpha0), as for hill-flv:
 *   lm = sqrt((Lmtu - lts)^2 + h^2),  cos(alpha) = (Lmtu - lts)/lm,  dlm/dt = v_mtu cos(alpha)      (D.6)
 *   F_T = max(0, F0 (a fL fV + fPE) cos(alpha))   (a muscle only pulls: fPE and fV can go below 0) (D.7)
 * An MTU shorter than lts has a slack (buckled) tendon and no force. v~ = (dlm/dt)/(vmax lopt).
 *
 * Activation step: the linear ODE with its rate coefficient k(a) frozen is solved exactly,
 * a <- e + (a - e) exp(-k dt); k is taken at the midpoint (predictor: half step with k(a_n)).
 * Second order, stays between a_n and e for any dt (k > 0), so it never overshoots.
 */
#include "law_degroote.h"

#include <math.h>
#include <string.h>
#include <stddef.h>

#include "law_util.h"
#include "muscle_law_class.h"

/* (D.1) */
static const double DG_B[3][4] = {
    {0.814483478343008, 1.055033428970575, 0.162384573599574, 0.063303448465465},
    {0.433004984392647, 0.716775413397760, -0.029947116970696, 0.200356847296188},
    {0.1, 1.0, 0.35355339059327376, 0.0}, /* b33 = 0.5 sqrt(0.5) */
};
/* (D.2) */
#define DG_KPE 4.0
/* (D.3) */
#define DG_D1 (-0.318323436899127)
#define DG_D2 (-8.149156043475250)
#define DG_D3 (-0.374121508647863)
#define DG_D4 0.885644059915004
/* (D.4) */
#define DG_C1 0.2
#define DG_C2 0.995
#define DG_C3 0.25

DeGrooteParams degroote_default_params(void) {
    DeGrooteParams p;
    memset(&p, 0, sizeof p); /* tendon_slack_auto 0, and the padding, for byte comparisons */
    p.max_isometric_force = 1000.0;
    p.optimal_fiber_length = 0.1;
    p.tendon_slack_length = 0.2;
    p.pennation_angle = 0.0;
    p.max_contraction_velocity = 10.0;
    p.passive_strain_at_one = 0.6;
    p.tendon_strain_at_one = 0.049;
    p.tau_act = 0.015;
    p.tau_deact = 0.060;
    p.activation_smoothing = 10.0;
    p.min_activation = 0.0;
    return p;
}

double degroote_active_fl(double lm_norm) {
    double f = 0.0;
    for (int i = 0; i < 3; i++) {
        double num = lm_norm - DG_B[i][1], den = DG_B[i][2] + DG_B[i][3] * lm_norm;
        f += DG_B[i][0] * exp(-0.5 * num * num / (den * den));
    }
    return f;
}

double degroote_passive_fl(const DeGrooteParams *p, double lm_norm) {
    return (exp(DG_KPE * (lm_norm - 1.0) / p->passive_strain_at_one) - 1.0) / (exp(DG_KPE) - 1.0);
}

double degroote_fv(double v_norm) {
    double x = DG_D2 * v_norm + DG_D3;
    return DG_D1 * log(x + sqrt(x * x + 1.0)) + DG_D4;
}

double degroote_fv_inverse(double fv) { return (sinh((fv - DG_D4) / DG_D1) - DG_D3) / DG_D2; }

double degroote_tendon_kt(const DeGrooteParams *p) {
    return log((1.0 + DG_C3) / DG_C1) / (1.0 + p->tendon_strain_at_one - DG_C2);
}

double degroote_tendon_fl(const DeGrooteParams *p, double lt_norm) {
    return DG_C1 * exp(degroote_tendon_kt(p) * (lt_norm - DG_C2)) - DG_C3;
}

double degroote_tendon_fl_inverse(const DeGrooteParams *p, double ft) {
    return log((ft + DG_C3) / DG_C1) / degroote_tendon_kt(p) + DG_C2;
}

static double dg_clamp_activation(const DeGrooteParams *p, double a) {
    return clampd(a, clampd(p->min_activation, 0.0, 1.0), 1.0);
}

/* forces from the kinematics already in r (fiber_length, fiber_velocity, cos_alpha, activation) */
static void dg_fill_forces(const DeGrooteParams *p, DeGrooteResult *r) {
    const double f0 = p->max_isometric_force;
    r->fiber_length_norm = r->fiber_length / p->optimal_fiber_length;
    r->fiber_velocity_norm = r->fiber_velocity / (p->max_contraction_velocity * p->optimal_fiber_length);
    r->fl = degroote_active_fl(r->fiber_length_norm);
    r->fv = degroote_fv(r->fiber_velocity_norm);
    r->fpe = degroote_passive_fl(p, r->fiber_length_norm);
    r->active_force = f0 * r->activation * r->fl * r->fv;
    r->passive_force = f0 * r->fpe;
    r->fiber_force = r->active_force + r->passive_force;
    r->tendon_force = r->fiber_force * r->cos_alpha;
    if (r->tendon_force < 0.0) r->tendon_force = 0.0; /* NaN stays NaN for the fault check */
}

DeGrooteResult degroote_rigid(const DeGrooteParams *p, double mtu_length, double mtu_velocity, double activation) {
    DeGrooteResult r = {0};
    const double h = p->optimal_fiber_length * sin(p->pennation_angle);
    const double d = mtu_length - p->tendon_slack_length;
    r.activation = dg_clamp_activation(p, activation);
    if (!(d > 0.0)) { /* slack tendon: the fibre cannot be stretched, no force */
        r.slack = 1;
        r.fiber_length = h;
        r.cos_alpha = h > 0.0 ? 0.0 : 1.0;
        r.fiber_length_norm = h / p->optimal_fiber_length;
        r.fl = degroote_active_fl(r.fiber_length_norm);
        r.fv = 1.0;
        return r;
    }
    r.fiber_length = sqrt(d * d + h * h);
    r.cos_alpha = d / r.fiber_length;
    r.fiber_velocity = mtu_velocity * r.cos_alpha;
    dg_fill_forces(p, &r);
    return r;
}

DeGrooteResult degroote_compliant_eval(const DeGrooteParams *p, double mtu_length, double norm_tendon_force,
                                       double activation) {
    DeGrooteResult r = {0};
    const double h = p->optimal_fiber_length * sin(p->pennation_angle);
    const double lt = p->tendon_slack_length * degroote_tendon_fl_inverse(p, norm_tendon_force);
    const double d = mtu_length - lt; /* fibre length along the tendon */
    r.activation = dg_clamp_activation(p, activation);
    r.fiber_length = sqrt(d * d + h * h);
    r.cos_alpha = r.fiber_length > 0.0 ? d / r.fiber_length : 1.0;
    r.fiber_length_norm = r.fiber_length / p->optimal_fiber_length;
    r.fl = degroote_active_fl(r.fiber_length_norm);
    r.fpe = degroote_passive_fl(p, r.fiber_length_norm);
    /* the force-velocity multiplier that balances fibre and tendon: fT = (a fL fV + fPE) cos(alpha) */
    double afl = r.activation * r.fl;
    r.fv = afl > 0.0 && r.cos_alpha > 0.0 ? (norm_tendon_force / r.cos_alpha - r.fpe) / afl : 1.0;
    r.fiber_velocity_norm = degroote_fv_inverse(r.fv);
    r.fiber_velocity = r.fiber_velocity_norm * p->max_contraction_velocity * p->optimal_fiber_length;
    const double f0 = p->max_isometric_force;
    r.active_force = f0 * afl * r.fv;
    r.passive_force = f0 * r.fpe;
    r.fiber_force = r.active_force + r.passive_force;
    r.tendon_force = f0 * norm_tendon_force;
    return r;
}

/* the bracket of (D.5): da/dt = (e - a) k(a, e), k > 0 */
static double dg_rate_coefficient(const DeGrooteParams *p, double a, double e) {
    double f = 0.5 + 0.5 * tanh(p->activation_smoothing * (e - a));
    double g = 0.5 + 1.5 * a;
    return f / (p->tau_act * g) + (1.0 - f) * g / p->tau_deact;
}

double degroote_activation_rate(const DeGrooteParams *p, double activation, double excitation) {
    double a = dg_clamp_activation(p, activation), e = dg_clamp_activation(p, excitation);
    return (e - a) * dg_rate_coefficient(p, a, e);
}

double degroote_activation_step(const DeGrooteParams *p, double activation, double excitation, double dt_s) {
    double a = dg_clamp_activation(p, activation), e = dg_clamp_activation(p, excitation);
    if (!(dt_s > 0.0)) return a;
    double k0 = dg_rate_coefficient(p, a, e);
    double a_mid = e + (a - e) * exp(-0.5 * dt_s * k0);
    double k1 = dg_rate_coefficient(p, a_mid, e);
    return dg_clamp_activation(p, e + (a - e) * exp(-dt_s * k1));
}

/* ---------------------------------------------------------------------------------------------
 * the law's class (muscle_law.h) and its parameter schema
 * ------------------------------------------------------------------------------------------- */

#define DG_NUM(key, field, unit_, scale_, def_, lo_, hi_, flags_, help_)                                \
    {.name = key, .type = SCHEMA_NUMBER, .offset = offsetof(DeGrooteParams, field), .unit = unit_,    \
     .scale = scale_, .def = {def_}, .lo = lo_, .hi = hi_, .flags = flags_, .help = help_}

static const SchemaKey degroote_keys[] = {
    DG_NUM("max_isometric_force", max_isometric_force, "N", 0, 1000, 0, 1e5, SCHEMA_LO_OPEN, "maximum isometric force F0"),
    DG_NUM("optimal_fiber_length", optimal_fiber_length, "m", 0, 0.1, 0, 2, SCHEMA_LO_OPEN, "optimal fibre length lopt"),
    {.name = "tendon_slack_length", .type = SCHEMA_NUMBER, .offset = offsetof(DeGrooteParams, tendon_slack_length),
     .unit = "m", .def = {0.2}, .lo = 0, .hi = 2, .flags = SCHEMA_AUTO,
     .set_offset = offsetof(DeGrooteParams, tendon_slack_auto),
     .help = "tendon slack length lts (rigid tendon); auto: the fibre at optimal length at slack_pose_deg"},
    DG_NUM("pennation_deg", pennation_angle, "deg", 0.017453292519943295, 0, 0, 60, 0, "pennation angle at lopt"),
    DG_NUM("max_contraction_velocity", max_contraction_velocity, "optimal lengths/s", 0, 10, 0, 100, SCHEMA_LO_OPEN,
           "maximum fibre velocity vmax (v~ = 1)"),
    DG_NUM("passive_fiber_strain_at_one_norm_force", passive_strain_at_one, "", 0, 0.6, 0, 5, SCHEMA_LO_OPEN,
           "fibre strain e0 where the passive force is F0"),
    DG_NUM("tendon_strain_at_one_norm_force", tendon_strain_at_one, "", 0, 0.049, 0.005, 1, SCHEMA_LO_OPEN,
           "tendon strain where the tendon force is F0 (sets kT; the paper's kT 35 is 0.0474)"),
    DG_NUM("activation_time_constant", tau_act, "s", 0, 0.015, 0, 10, SCHEMA_LO_OPEN, "activation time constant tau_a"),
    DG_NUM("deactivation_time_constant", tau_deact, "s", 0, 0.060, 0, 10, SCHEMA_LO_OPEN, "deactivation time constant tau_d"),
    DG_NUM("activation_smoothing", activation_smoothing, "", 0, 10, 0, 1e4, SCHEMA_LO_OPEN,
           "b: sharpness of the tanh switch between activation and deactivation"),
    DG_NUM("min_activation", min_activation, "", 0, 0, 0, 1, SCHEMA_HI_OPEN, "lower bound of activation"),
};
const SchemaSection degroote_params_schema = {
    "model.muscles.*name*.degroote", degroote_keys, (int)(sizeof degroote_keys / sizeof degroote_keys[0]),
    "De Groote et al. 2016 smooth Hill-type muscle with a rigid tendon (law degroote)"};

static void dg_defaults(void *params) { *(DeGrooteParams *)params = degroote_default_params(); }

static double dg_init(const void *params, double initial_length_m, double excitation, void *state) {
    (void)initial_length_m;
    DeGrooteLawState *s = state;
    s->activation = dg_clamp_activation(params, excitation);
    return s->activation;
}

static double dg_step(const void *params, void *state, double length_m, double speed_mps, double excitation,
                      double dt_s, MuscleLawOutput *out) {
    const DeGrooteParams *p = params;
    DeGrooteLawState *s = state;
    s->activation = degroote_activation_step(p, s->activation, excitation, dt_s);
    DeGrooteResult r = degroote_rigid(p, length_m, speed_mps, s->activation);
    out->active_force = r.active_force;
    out->activation = s->activation;
    out->fiber_length = r.fiber_length;
    /* slack: the fibre is held at its shortest, the pennation height lopt sin(alpha0) */
    out->flags = r.slack ? (MUSCLE_LAW_FIBER_AT_MIN | MUSCLE_LAW_TENDON_SLACK) : 0u;
    return r.tendon_force;
}

static double dg_max_force(const void *params) { return ((const DeGrooteParams *)params)->max_isometric_force; }

/* force-length-velocity at this frame with a rigid tendon: F0 fL fV cos(alpha) per unit
 * activation and F0 fPE cos(alpha); a slack tendon pulls nothing */
static void dg_capacity(const void *params, double length_m, double speed_mps, double *active, double *passive) {
    DeGrooteResult r = degroote_rigid((const DeGrooteParams *)params, length_m, speed_mps, 1.0);
    *active = r.slack ? 0.0 : r.active_force * r.cos_alpha;
    *passive = r.slack ? 0.0 : r.passive_force * r.cos_alpha;
}

static void dg_fiber_lengths(const void *params, double length_m, double *fiber_m, double *tendon_m, double *norm) {
    const DeGrooteParams *p = params;
    DeGrooteResult r = degroote_rigid(p, length_m, 0.0, 0.0);
    *fiber_m = r.fiber_length;
    *tendon_m = length_m - r.fiber_length * r.cos_alpha;
    *norm = r.fiber_length_norm;
}

static int dg_slack_is_auto(const void *params) { return ((const DeGrooteParams *)params)->tendon_slack_auto; }

/* fibre at lopt: its projection on the path is sqrt(lopt^2 - h^2) = lopt cos(alpha0) */
static double dg_fit_slack(void *params, double length_m) {
    DeGrooteParams *p = params;
    double lts = length_m - p->optimal_fiber_length * cos(p->pennation_angle);
    if (!(lts > 0.0)) return -1.0;
    p->tendon_slack_length = lts;
    return lts;
}

const MuscleLawClass muscle_law_degroote = {
    .name = "degroote",
    .section = "degroote",
    .params_schema = &degroote_params_schema,
    .params_size = sizeof(DeGrooteParams),
    .state_size = sizeof(DeGrooteLawState),
    .drive = MUSCLE_DRIVE_EXCITATION,
    .defaults = dg_defaults,
    .init = dg_init,
    .step = dg_step,
    .drive_for = muscle_law_drive_is_excitation,
    .capacity = dg_capacity,
    .max_force = dg_max_force,
    .fiber_lengths = dg_fiber_lengths,
    .slack_is_auto = dg_slack_is_auto,
    .fit_slack = dg_fit_slack,
};
