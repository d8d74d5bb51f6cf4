/* law_linear_hill.c: the AnimatLab linear-Hill muscle law (pure: no ODE, no allocation, no globals, no I/O).
 *
 * Units: SI (m, N, s, V) unless a name says otherwise; the neuron keeps AnimatLab's internal
 * mV / nA / ms. Sign convention for every velocity here: positive = lengthening.
 *
 * AnimatLab linear-Hill muscle (LinearHillMuscle)
 *
 * Source: AnimatLab 2 public source, NeuroRoboticTech/AnimatLabPublicSource,
 * Libraries/AnimatSim/LinearHillMuscle.cpp (unchanged since 2011), SigmoidGain.cpp,
 * LengthTensionGain.cpp.
 * The model is the Shadmehr & Wise linear Hill form (series spring Kse, parallel spring Kpe,
 * damper B in parallel with Kpe, contractile force A):
 *
 *     dT/dt = (Kse / B) [ Kpe x + B v - (1 + Kpe/Kse) T_int + A ]                    (1.1)
 *
 *     x = L - L_rest      displacement, m (NOT clipped at 0)
 *     v = dL/dt           lengthening speed, m/s; AnimatLab: v = (L - L_prev)/dt (backward difference)
 *     A = TL(L) ST(Vm)    active force, N
 *     TL(L)  = max(0, 1 - (L - L_rest)^2 / Lwidth^2)                                  (1.2)
 *     ST(Vm) = D + B_st / (1 + exp(C (A_x - Vm))), clamped >= 0                        (1.3)
 *              strict limits when enabled: Vm < lower -> lower_output, Vm > upper -> upper_output,
 *              Vm exactly on a limit still goes through the sigmoid.
 *
 * Integration, in AnimatLab's order, once per physics step dt: L_prev = previous L, new L,
 * x, v, A, forward Euler T_int += dT/dt dt, output T = clamp(T_int, 0, MaxTension). Only the
 * output is clamped; T_int stays unclamped (AnimatLab: keeps the time constant right when a slack
 * muscle is re-stretched). AnimatLab uses float; we use double (differences ~1e-7 relative).
 * Closed forms: isometric steady state T_ss = (Kpe x + A)/(1 + Kpe/Kse); time constant
 * tau_T = B/(Kse + Kpe) (0.1 s with the paper's 1000/200/120); Euler factor dt/tau_T = 0.01 at 1 ms.
 *
 * Defaults = the Limb Stiffness / Stretch Reflex arm (= the paper's constants): Kse 1000 N/m,
 * Kpe 200 N/m, B 120 N s/m, MaxTension 100 N, ST: x-offset -0.040 V, amplitude 1000 N,
 * steepness 150 /V, y-offset 0 N, limits on: -0.100 V -> 0 N, 0 V -> 1000 N.
 * rest_length and l_width default to 0 = "from the geometry": when a muscle first gets its
 * attachments, AnimatLab's GUI sets RestingLength to the current path length and Lwidth to 0.3 x
 * that length (AttachmentsTypeEditor.vb); the simulator must do the same at start with
 * linear_hill_with_rest_length() (the shipped arm itself uses L_rest 0.33534 m, Lwidth 0.10 m).
 * AnimatLab skips applying forces when T <= 1e-5 N; that is the force applier's business.
 *
 * Velocity source: linear_hill_step() uses AnimatLab's backward difference (default, faithful:
 * one step of lag in v); linear_hill_step_v() takes the analytic dL/dt the simulator gets from
 * the path (dL/dt = J(q) qdot), which removes that lag. Both update length_prev.
 */
#include "law_linear_hill.h"

#include <math.h>
#include <stddef.h>

#include "muscle_law_class.h"

#include "law_util.h"

/* Limb Stiffness arm values; rest_length/l_width 0 = set from the initial path length */
LinearHillParams linear_hill_default_params(void) {
    LinearHillParams p;
    p.kse = 1000.0;
    p.kpe = 200.0;
    p.damping_b = 120.0;
    p.max_tension = 100.0;
    p.rest_length = 0.0;
    p.l_width = 0.0;
    p.st_x_offset = -0.040;
    p.st_amplitude = 1000.0;
    p.st_steepness = 150.0;
    p.st_y_offset = 0.0;
    p.st_use_limits = 1;
    p.st_lower_limit = -0.100;
    p.st_lower_output = 0.0;
    p.st_upper_limit = 0.0;
    p.st_upper_output = 1000.0;
    return p;
}

/* AnimatLab GUI rule: RestingLength = initial length, Lwidth = 0.3 x that, where unset (0) */
LinearHillParams linear_hill_with_rest_length(LinearHillParams p, double initial_length_m) {
    if (p.rest_length <= 0.0) p.rest_length = initial_length_m;
    if (p.l_width <= 0.0) p.l_width = 0.3 * p.rest_length;
    return p;
}

/* reset state: no tension, previous length = initial length */
LinearHillState linear_hill_init_state(double initial_length_m) {
    LinearHillState s;
    s.tension_internal = 0.0;
    s.length_prev = initial_length_m;
    return s;
}

/* inverted parabola in absolute length; a zero width is the limit of a vanishing parabola */
double linear_hill_length_tension(const LinearHillParams *p, double length_m) {
    double d = length_m - p->rest_length;
    double w = p->l_width;
    if (!(w > 0.0)) return d == 0.0 ? 1.0 : 0.0;
    double tl = 1.0 - (d * d) / (w * w);
    return tl > 0.0 || isnan(tl) ? tl : 0.0; /* NaN stays NaN */
}

/* four-parameter sigmoid with AnimatLab's strict limits, clamped >= 0 */
double linear_hill_stimulus_tension(const LinearHillParams *p, double voltage_V) {
    double st;
    if (p->st_use_limits && voltage_V < p->st_lower_limit) {
        st = p->st_lower_output;
    } else if (p->st_use_limits && voltage_V > p->st_upper_limit) {
        st = p->st_upper_output;
    } else {
        /* exp overflows to inf beyond ~709; the amplitude term is then exactly 0 */
        double arg = p->st_steepness * (p->st_x_offset - voltage_V);
        st = p->st_y_offset + (arg > 700.0 ? 0.0 : p->st_amplitude / (1.0 + exp(arg)));
    }
    return st > 0.0 || isnan(st) ? st : 0.0; /* NaN stays NaN */
}

/* eq. (1.1); invalid stiffness/damping (<= 0) gives a zero rate (the loader validates) */
double linear_hill_tension_rate(const LinearHillParams *p, double t_int, double displacement,
                                double velocity, double active_force) {
    double kse = p->kse, kpe = p->kpe, b = p->damping_b;
    if (!(kse > 0.0) || !(b > 0.0)) return 0.0;
    return (kse / b) * (kpe * displacement + b * velocity - (1.0 + kpe / kse) * t_int + active_force);
}

/* output clamp; T_int itself is never clamped */
double linear_hill_output_tension(const LinearHillParams *p, double t_int) {
    return clampd(t_int, 0.0, p->max_tension);
}

/* (Kpe x + A) / (1 + Kpe/Kse) */
double linear_hill_isometric_tension(const LinearHillParams *p, double displacement, double active_force) {
    if (!(p->kse > 0.0)) return 0.0;
    double den = 1.0 + p->kpe / p->kse;
    if (!(den > 0.0)) return 0.0;
    return (p->kpe * displacement + active_force) / den;
}

/* B / (Kse + Kpe) */
double linear_hill_time_constant(const LinearHillParams *p) {
    double k = p->kse + p->kpe;
    return k > 0.0 ? p->damping_b / k : 0.0;
}

/* eigenvalue -(Kse + Kpe)/B of eq. (1.1): Euler factor, largest stable dt and Kse */
LinearHillStability linear_hill_stability(const LinearHillParams *p, double dt_s) {
    LinearHillStability st;
    double k = p->kse + p->kpe, b = p->damping_b;
    st.euler_factor = b > 0.0 ? dt_s * k / b : INFINITY;
    st.max_stable_dt = k > 0.0 ? 2.0 * b / k : INFINITY;
    st.max_stable_kse = dt_s > 0.0 ? 2.0 * b / dt_s - p->kpe : INFINITY;
    return st;
}

/* the AnimatLab update with a given lengthening speed */
/* the step with the active force a = length-tension x stimulus-tension already computed */
static double linear_hill_advance_active(const LinearHillParams *p, LinearHillState *s, double length_m,
                                         double velocity, double a, double dt_s) {
    /* displacement (unclipped) */
    double x = length_m - p->rest_length;
    /* forward Euler on the internal tension */
    if (dt_s > 0.0) {
        s->tension_internal += linear_hill_tension_rate(p, s->tension_internal, x, velocity, a) * dt_s;
    }
    s->length_prev = length_m;
    return linear_hill_output_tension(p, s->tension_internal);
}

static double linear_hill_advance(const LinearHillParams *p, LinearHillState *s, double length_m,
                                  double velocity, double voltage_V, double dt_s) {
    double a = linear_hill_length_tension(p, length_m) * linear_hill_stimulus_tension(p, voltage_V);
    return linear_hill_advance_active(p, s, length_m, velocity, a, dt_s);
}

/* AnimatLab step: velocity from the backward difference of the path length */
double linear_hill_step(const LinearHillParams *p, LinearHillState *s, double length_m,
                        double voltage_V, double dt_s) {
    double v = dt_s > 0.0 ? (length_m - s->length_prev) / dt_s : 0.0;
    return linear_hill_advance(p, s, length_m, v, voltage_V, dt_s);
}

/* variant: caller-supplied (analytic) lengthening speed */
double linear_hill_step_v(const LinearHillParams *p, LinearHillState *s, double length_m,
                          double velocity_mps, double voltage_V, double dt_s) {
    return linear_hill_advance(p, s, length_m, velocity_mps, voltage_V, dt_s);
}

/* ---------------------------------------------------------------------------------------------
 * the law's class (muscle_law.h) and its parameter schema
 * ------------------------------------------------------------------------------------------- */

#define LH_NUM(key, field, unit_, scale_, def_, lo_, hi_, flags_, help_)                                  \
    {.name = key, .type = SCHEMA_NUMBER, .offset = offsetof(LinearHillParams, field), .unit = unit_,    \
     .scale = scale_, .def = {def_}, .lo = lo_, .hi = hi_, .flags = flags_, .help = help_}

static const SchemaKey linear_hill_st_keys[] = {
    LH_NUM("x_offset_mV", st_x_offset, "mV", 0.001, -40, -1000, 1000, 0, "stimulus-tension sigmoid centre A_x"),
    LH_NUM("amplitude", st_amplitude, "N", 0, 1000, 0, 1e5, 0, "sigmoid amplitude B"),
    LH_NUM("steepness_per_V", st_steepness, "1/V", 0, 150, 0, 1e5, 0, "sigmoid steepness C"),
    LH_NUM("y_offset", st_y_offset, "N", 0, 0, -1e5, 1e5, 0, "sigmoid offset D"),
    {.name = "use_limits", .type = SCHEMA_BOOL, .offset = offsetof(LinearHillParams, st_use_limits), .unit = "",
     .def = {1}, .flags = SCHEMA_NO_RANGE, .help = "apply the strict lower/upper limits below"},
    LH_NUM("lower_limit_mV", st_lower_limit, "mV", 0.001, -100, -1000, 1000, 0,
           "below this voltage the output is lower_output (must be below upper_limit_mV)"),
    LH_NUM("lower_output", st_lower_output, "N", 0, 0, -1e5, 1e5, 0, "output below the lower limit"),
    LH_NUM("upper_limit_mV", st_upper_limit, "mV", 0.001, 0, -1000, 1000, 0, "above this voltage the output is upper_output"),
    LH_NUM("upper_output", st_upper_output, "N", 0, 1000, -1e5, 1e5, 0, "output above the upper limit"),
};
static const SchemaSection linear_hill_st_section = {
    "model.muscles.*name*.linear_hill.stimulus_tension", linear_hill_st_keys,
    (int)(sizeof linear_hill_st_keys / sizeof linear_hill_st_keys[0]),
    "stimulus-tension curve ST(V) = D + B / (1 + exp(C (A_x - V))), clamped >= 0"};

static const SchemaKey linear_hill_keys[] = {
    LH_NUM("kse", kse, "N/m", 0, 1000, 0, 1e7, SCHEMA_LO_OPEN, "series-elastic stiffness Kse; also timestep x (kse + kpe) / damping < 2 (explicit Euler; warned above 1)"),
    LH_NUM("kpe", kpe, "N/m", 0, 200, 0, 1e7, 0, "parallel-elastic stiffness Kpe"),
    LH_NUM("damping", damping_b, "N s/m", 0, 120, 0, 1e6, SCHEMA_LO_OPEN, "parallel damper B"),
    LH_NUM("max_tension", max_tension, "N", 0, 100, 0, 1e5, SCHEMA_LO_OPEN, "upper clamp of the output tension"),
    LH_NUM("rest_length", rest_length, "m", 0, 0, 0, 2, 0, "length-tension rest length; 0 = the initial path length"),
    LH_NUM("l_width", l_width, "m", 0, 0, 0, 2, 0, "length-tension half width; 0 = 0.3 x rest length"),
    {.name = "stimulus_tension", .type = SCHEMA_SECTION, .offset = 0, .sub = &linear_hill_st_section,
     .help = "the stimulus-tension sigmoid"},
};
const SchemaSection linear_hill_params_schema = {
    "model.muscles.*name*.linear_hill", linear_hill_keys, (int)(sizeof linear_hill_keys / sizeof linear_hill_keys[0]),
    "AnimatLab linear-Hill muscle (law linear-hill)"};

static void lh_defaults(void *params) { *(LinearHillParams *)params = linear_hill_default_params(); }

static double lh_init(const void *params, double initial_length_m, double excitation, void *state) {
    (void)excitation;
    LinearHillLawState *s = state;
    s->params = linear_hill_with_rest_length(*(const LinearHillParams *)params, initial_length_m);
    s->state = linear_hill_init_state(initial_length_m);
    return 0.0;
}

/* isometric steady state (v = 0, dT/dt = 0): T_int = (Kpe x + TL ST(V)) / (1 + Kpe/Kse) */
static void lh_settle(void *state, double length_m, double voltage_V) {
    LinearHillLawState *s = state;
    const LinearHillParams *p = &s->params;
    double active = linear_hill_length_tension(p, length_m) * linear_hill_stimulus_tension(p, voltage_V);
    s->state.tension_internal = (p->kpe * (length_m - p->rest_length) + active) / (1.0 + p->kpe / p->kse);
    s->state.length_prev = length_m;
}

/* AnimatLab order: the muscle uses the voltage its neuron had after the last step; the speed is
 * AnimatLab's backward difference inside linear_hill_step, so speed_mps is not used */
static double lh_step(const void *params, void *state, double length_m, double speed_mps, double voltage_V,
                      double dt_s, MuscleLawOutput *out) {
    (void)params;
    (void)speed_mps;
    LinearHillLawState *s = state;
    const LinearHillParams *p = &s->params;
    /* linear_hill_step, with the active force computed once for the step and the output */
    double a = linear_hill_length_tension(p, length_m) * linear_hill_stimulus_tension(p, voltage_V);
    double v = dt_s > 0.0 ? (length_m - s->state.length_prev) / dt_s : 0.0;
    double T = linear_hill_advance_active(p, &s->state, length_m, v, a, dt_s);
    out->active_force = a;
    /* neural drive: where the voltage sits between the curve's lower limit (rest) and its
     * midpoint (half of the stimulus-tension amplitude), 0..1 */
    double v0 = p->st_use_limits ? p->st_lower_limit : p->st_x_offset - 0.06;
    double span = p->st_x_offset - v0;
    out->activation = span > 0 ? clampd((voltage_V - v0) / span, 0.0, 1.0) : 0.0; /* NaN stays NaN */
    out->fiber_length = 0.0;
    /* the output clamp of linear_hill_output_tension, T_int itself unclamped */
    double t_int = s->state.tension_internal;
    out->flags = (t_int > p->max_tension || t_int < 0.0) ? MUSCLE_LAW_TENSION_CLAMPED : 0u;
    return T;
}

/* the inverse of the neural drive in lh_step: the voltage at which the drive is u */
static double lh_drive_for(const void *state, double u) {
    const LinearHillParams *p = &((const LinearHillLawState *)state)->params;
    double v0 = p->st_use_limits ? p->st_lower_limit : p->st_x_offset - 0.06;
    return v0 + u * (p->st_x_offset - v0);
}

/* the linear-Hill muscle's tension scales with its stimulus up to max_tension; no passive part
 * independent of the stimulus is modelled separately here */
static void lh_capacity(const void *params, double length_m, double speed_mps, double *active, double *passive) {
    (void)length_m;
    (void)speed_mps;
    *active = ((const LinearHillParams *)params)->max_tension;
    *passive = 0.0;
}

static double lh_max_force(const void *params) { return ((const LinearHillParams *)params)->max_tension; }

const MuscleLawClass muscle_law_linear_hill = {
    .name = "linear-hill",
    .section = "linear_hill",
    .params_schema = &linear_hill_params_schema,
    .params_size = sizeof(LinearHillParams),
    .state_size = sizeof(LinearHillLawState),
    .drive = MUSCLE_DRIVE_VOLTAGE,
    .defaults = lh_defaults,
    .init = lh_init,
    .step = lh_step,
    .drive_for = lh_drive_for,
    .capacity = lh_capacity,
    .max_force = lh_max_force,
    .settle = lh_settle,
};
