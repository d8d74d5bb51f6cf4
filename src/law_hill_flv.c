/* law_hill_flv.c: the Thelen 2003 Hill-type musculotendon law (hill-flv) (pure: no ODE, no allocation, no globals, no I/O).
 *
 * Units: SI (m, N, s, V) unless a name says otherwise; the neuron keeps AnimatLab's internal
 * mV / nA / ms. Sign convention for every velocity here: positive = lengthening.
 *
 * Hill-type musculotendon unit, Thelen 2003 as in OpenSim Thelen2003Muscle
 *
 * Sources: Thelen DG, "Adjustment of muscle mechanics model parameters to simulate dynamic
 * contractions in older adults", J Biomech Eng 125:70-77, 2003; OpenSim opensim-core
 * OpenSim/Actuators/Thelen2003Muscle.cpp, MuscleFirstOrderActivationDynamicModel.cpp,
 * MuscleFixedWidthPennationModel; Hill AV, Proc R Soc B 126:136-195, 1938 (the hyperbola, paper
 * section IV eq. (1)). Normalised quantities: lm~ = lm/lopt, v~ = (dlm/dt)/(vmax lopt), f = F/F0.
 *
 *   active force-length   fL = exp(-(lm~ - 1)^2 / gamma)                                    (3.1)
 *   passive force-length  fPE = (exp(kPE (lm~ - 1)/e0) - 1) / (exp(kPE) - 1), lm~ > 1; else 0 (3.2)
 *                         (fPE(1) = 0, fPE(1 + e0) = 1)
 *   force-velocity: Thelen's eqs. 6-7, which OpenSim's Thelen2003Muscle::calcdlceN evaluates as
 *   v~ = dlce/(vmax lopt) = (0.25 + 0.75 a)(f - 1)/b~ with b~ = 1 + f/Af (f <= 1) or
 *   b~ = c (1 + 1/Af)(Flen - f)/(Flen - 1) (f > 1), c = 2. Here it is solved for f (forward, from
 *   the fibre velocity), with x = v~ / (0.25 + 0.75 a), i.e. vmax_eff = (0.25 + 0.75 a) vmax
 *   (fv_activation_scaling; off: x = v~):
 *     shortening (-1 <= x <= 0): f = (1 + x) / (1 - x/Af)                                     (3.3)
 *       Hill's hyperbola exactly: (s + Af)(f + Af) = Af (1 + Af) with s = -x, i.e. in
 *       dimensional form (v + b)(F + a) = b (F0 + a), a = Af F0, b = Af vmax_eff lopt.
 *     lengthening (0 < x <= x0): f = (1 + k Flen x) / (1 + k x), k = c (1 + 1/Af) / (Flen - 1) (3.4)
 *       c = fv_ecc_slope_factor, 2 as Thelen/OpenSim (slope at v = 0 twice the shortening slope
 *       1 + 1/Af: continuous, kinked); c = 1 makes fV C1.
 *     linear extrapolation, as OpenSim (calcdlceN's linear branch), in both tails:
 *       x < -1:  f = (x + 1) / (1 + 1/Af)  (negative: faster than vmax_eff)
 *       x > x0:  f = f0 + (x - x0) c (1 + 1/Af)(Flen - f0)^2 / (Flen - 1)^2, f0 = thr Flen,
 *                x0 = (f0 - 1)(Flen - 1) / (c (1 + 1/Af)(Flen - f0)), thr = fv_extrap_threshold
 *                (a threshold at or below 1/Flen: linear from v = 0 with the eccentric slope)
 *   pennation, constant thickness (fixed-width parallelogram): h = lopt sin(alpha0),
 *                         sin(alpha) = h / lm; lm >= lmin = max(0.01 lopt, h / sin(alpha_max))   (3.5)
 *                         (alpha_max = max_pennation, OpenSim's maximum_pennation_angle acos(0.1))
 *   rigid tendon:         lm = sqrt((Lmtu - lts)^2 + h^2), cos(alpha) = (Lmtu - lts)/lm,
 *                         dlm/dt = (dLmtu/dt) cos(alpha)                                      (3.6)
 *                         an MTU too short for that (Lmtu - lts below the shortest fibre's
 *                         projection lmin cos(alpha)) has a slack tendon: F_T = 0
 *   force along the path  F_T = max(0, F0 (a fL fV + fPE) cos(alpha))                       (3.7)
 *                         (a tendon cannot push: the clamp only acts when fV < 0, i.e. when
 *                         the fibre shortens faster than vmax_eff)
 *   tendon (compliant):   eps = (lT - lts)/lts; fT = Ftoe/(e^kToe - 1) (exp(kToe eps/eToe) - 1)
 *                         for 0 < eps <= eToe, fT = klin (eps - eToe) + Ftoe above, 0 if slack;  (3.8)
 *                         kToe = 3, Ftoe = 0.33, eToe = 99 e0T e^3/(166 e^3 - 67) (~0.609 e0T),
 *                         klin = 0.67/(e0T - eToe) (~1.712/e0T): C1 at eToe and fT(e0T) = 1.
 *   activation (OpenSim MuscleFirstOrderActivationDynamicModel, a and u clamped to [amin, 1]):
 *                         da/dt = (u - a)/tau, tau = tau_act (0.5 + 1.5 a) if u > a,
 *                                                  tau_deact / (0.5 + 1.5 a) otherwise          (3.9)
 *
 * Compliant tendon (tendon: compliant): state = fibre length lm (m). hill_flv_compliant_step() integrates it with
 * backward (implicit) Euler: it finds lm_{n+1} such that
 *     F0 (a fL(lm) fV((lm - lm_n)/dt) + fPE(lm)) cos(alpha(lm)) = F0 fT(Lmtu_{n+1} - lm cos(alpha))
 * by bracketed bisection on [lmin, max(l_slack, lm_n)]. This evaluates the force-velocity curve
 * forward, so it never inverts fV (no singularity at a -> 0, fL -> 0 or f -> Flen), and it is
 * stable for any dt even though the fibre-tendon time constant is well below 1 ms at low
 * activation (where explicit integration of OpenSim's dlm/dt = fV^-1(...) would blow up).
 * First order in dt. A slack, unloaded MTU shortening faster than vmax keeps the tendon at its
 * slack length (the rigid-tendon answer). If the balance cannot be met above lmin, the fibre is
 * held at lmin (fiber_at_min).
 *
 * Activation step: exponential relaxation towards u with the time constant taken at the
 * midpoint of the step (predictor: half step with tau(a_n)); second order, bounded between a_n
 * and u for any dt, so stable at 1 ms with tau_act (0.5 + 1.5 a) >= 7.5 ms and beyond.
 *
 * Constants. Defaults are those of OpenSim 4's Thelen2003Muscle::constructProperties()
 * (opensim-core OpenSim/Actuators/Thelen2003Muscle.cpp): KshapeActive gamma 0.45,
 * KshapePassive kPE 5, FmaxMuscleStrain e0 0.6, Af 0.25, Flen 1.4, fv_linear_extrap_threshold
 * 0.95, FmaxTendonStrain e0T 0.04, activation_time_constant 0.015 s, deactivation_time_constant
 * 0.050 s, minimum_activation 0.01, maximum pennation acos(0.1); the eccentric factor (2 + 2/Af)
 * and the (0.25 + 0.75 a) velocity scaling are in its calcdlceN. Every one is settable per muscle
 * (the schema below). vmax 10 lopt/s and F0/lopt/lts (1000 N, 0.1 m, 0.2 m) are OpenSim's Muscle
 * defaults.
 */
#include "law_hill_flv.h"

#include <math.h>
#include <string.h>
#include <stddef.h>

#include "muscle_law_class.h"

#include "law_util.h"

/* Thelen tendon toe-region constants (Thelen 2003; exact forms from OpenSim calcfse) */
#define THELEN_KTOE 3.0
#define THELEN_FTOE 0.33

/* OpenSim 4 Thelen2003Muscle defaults (curves, activation), OpenSim Muscle geometry defaults */
HillFlvParams hill_flv_default_params(void) {
    HillFlvParams p;
    memset(&p, 0, sizeof p); /* tendon_slack_auto 0, and the padding */
    p.max_isometric_force = 1000.0;
    p.optimal_fiber_length = 0.1;
    p.tendon_slack_length = 0.2;
    p.pennation_angle = 0.0;
    p.max_contraction_velocity = 10.0;
    p.fl_gamma = 0.45;
    p.fpe_kpe = 5.0;
    p.fpe_e0 = 0.6;
    p.fv_af = 0.25;
    p.fv_flen = 1.4;
    p.fv_ecc_slope_factor = 2.0;
    p.fv_activation_scaling = 1;
    p.fv_extrap_threshold = 0.95;
    p.tendon_strain_at_f0 = 0.04;
    p.tendon_compliant = 0;
    p.max_pennation = 84.26082952273325 * 0.017453292519943295; /* acos(0.1), as the schema stores it */
    p.tau_act = 0.015;
    p.tau_deact = 0.050;
    p.min_activation = 0.01;
    return p;
}

/* eq. (3.1); gamma <= 0 degenerates to a spike at lm~ = 1 */
double hill_flv_active_fl(const HillFlvParams *p, double lm_norm) {
    double d = lm_norm - 1.0;
    if (!(p->fl_gamma > 0.0)) return d == 0.0 ? 1.0 : 0.0;
    return exp(-(d * d) / p->fl_gamma);
}

/* eq. (3.2); kPE -> 0 is the linear limit (lm~ - 1)/e0 */
double hill_flv_passive_fl(const HillFlvParams *p, double lm_norm) {
    if (!(lm_norm > 1.0) || !(p->fpe_e0 > 0.0)) return 0.0;
    double strain = (lm_norm - 1.0) / p->fpe_e0;
    double k = p->fpe_kpe;
    if (fabs(k) < 1e-12) return strain;
    return expm1(k * strain) / expm1(k);
}

/* eqs. (3.3)-(3.4) with OpenSim's linear tails */
double hill_flv_fv(const HillFlvParams *p, double v_norm) {
    double af = p->fv_af;
    double x = v_norm;
    if (!(af > 0.0)) return x == 0.0 ? 1.0 : (x < 0.0 ? 0.0 : 1.0);
    if (x <= 0.0) {
        /* shortening: Hill's hyperbola down to f = 0 at x = -1, then linear with the slope there */
        if (x < -1.0) return (x + 1.0) / (1.0 + 1.0 / af);
        return (1.0 + x) / (1.0 - x / af);
    }
    /* lengthening: hyperbola from 1 towards the asymptote Flen, linear beyond thr x Flen */
    double flen = p->fv_flen;
    double c = p->fv_ecc_slope_factor > 0.0 ? p->fv_ecc_slope_factor : 0.0;
    if (!(flen > 1.0) || !(c > 0.0)) return 1.0;
    double cc = c * (1.0 + 1.0 / af);
    double k = cc / (flen - 1.0);
    double f0 = p->fv_extrap_threshold * flen;
    if (!(f0 > 1.0)) f0 = 1.0;
    if (f0 > flen) f0 = flen; /* threshold above 1: no linear tail before the asymptote */
    if (f0 < flen) {
        double x0 = (f0 - 1.0) * (flen - 1.0) / (cc * (flen - f0));
        if (x > x0) return f0 + (x - x0) * cc * (flen - f0) * (flen - f0) / ((flen - 1.0) * (flen - 1.0));
    }
    return (1.0 + k * flen * x) / (1.0 + k * x);
}

/* eq. (3.8) */
double hill_flv_tendon_fl(const HillFlvParams *p, double tendon_strain) {
    double e0 = p->tendon_strain_at_f0;
    if (!(tendon_strain > 0.0) || !(e0 > 0.0)) return 0.0;
    double e3 = exp(THELEN_KTOE);
    double etoe = 99.0 * e0 * e3 / (166.0 * e3 - 67.0);
    double klin = (1.0 - THELEN_FTOE) / (e0 - etoe);
    if (tendon_strain <= etoe) return THELEN_FTOE / (e3 - 1.0) * expm1(THELEN_KTOE * tendon_strain / etoe);
    return klin * (tendon_strain - etoe) + THELEN_FTOE;
}

/* pennation parallelogram height h = lopt sin(alpha0), m */
static double hill_flv_height(const HillFlvParams *p) {
    return p->optimal_fiber_length * sin(p->pennation_angle);
}

/* eq. (3.5): 1 % of lopt, or the length at the maximum pennation (OpenSim's acos(0.1)) */
double hill_flv_min_fiber_length(const HillFlvParams *p) {
    double lmin_abs = 0.01 * p->optimal_fiber_length;
    double s = sin(p->max_pennation);
    double lmin_pen = s > 0.0 ? fabs(hill_flv_height(p)) / s : 0.0;
    return lmin_abs > lmin_pen ? lmin_abs : lmin_pen;
}

/* activation clamped to [amin, 1] */
static double hill_flv_clamp_activation(const HillFlvParams *p, double a) {
    double amin = clampd(p->min_activation, 0.0, 1.0);
    return clampd(a, amin, 1.0);
}

/* normalised fibre velocity v~ = v / (vmax_eff lopt); invalid vmax or lopt gives 0 */
static double hill_flv_norm_velocity(const HillFlvParams *p, double fiber_velocity, double a) {
    double vmax = p->max_contraction_velocity;
    if (p->fv_activation_scaling) vmax *= 0.25 + 0.75 * a;
    double scale = vmax * p->optimal_fiber_length;
    return scale > 0.0 ? fiber_velocity / scale : 0.0;
}

/* curves and forces for a result whose fibre length, velocity and cos(alpha) are set */
static void hill_flv_fill_forces(const HillFlvParams *p, HillFlvResult *r) {
    double lopt = p->optimal_fiber_length;
    double f0 = p->max_isometric_force;
    r->fiber_length_norm = lopt > 0.0 ? r->fiber_length / lopt : 0.0;
    r->fiber_velocity_norm = hill_flv_norm_velocity(p, r->fiber_velocity, r->activation);
    r->fl = hill_flv_active_fl(p, r->fiber_length_norm);
    r->fv = hill_flv_fv(p, r->fiber_velocity_norm);
    r->fpe = hill_flv_passive_fl(p, r->fiber_length_norm);
    r->active_force = f0 * r->activation * r->fl * r->fv;
    r->passive_force = f0 * r->fpe;
    r->fiber_force = r->active_force + r->passive_force;
}

/* eq. (3.6)-(3.7), rigid tendon */
HillFlvResult hill_flv_rigid(const HillFlvParams *p, double mtu_length, double mtu_velocity,
                             double activation) {
    HillFlvResult r = {0};
    double h = hill_flv_height(p);
    double lmin = hill_flv_min_fiber_length(p);
    double along = mtu_length - p->tendon_slack_length;
    double lm = sqrt(along * along + h * h);
    r.activation = hill_flv_clamp_activation(p, activation);
    if (isnan(mtu_length)) {
        /* a non-finite path stays visible in the force (the simulator's fault check) */
        r.fiber_length = r.tendon_length = r.fiber_force = r.tendon_force = NAN;
        return r;
    }
    /* geometry */
    if (along > 0.0 && lm >= lmin) {
        r.fiber_length = lm;
        r.cos_alpha = along / lm;
        r.fiber_velocity = mtu_velocity * r.cos_alpha;
    } else {
        /* MTU shorter than the tendon plus the shortest fibre: the fibre cannot shorten past
         * lmin, so the inextensible tendon is shorter than its slack length, i.e. slack. A
         * slack tendon transmits nothing: every force is 0 (the fibre, unloaded, is held at
         * lmin and at rest) */
        r.fiber_length = lmin;
        r.cos_alpha = lmin > 0.0 ? sqrt(clampd(1.0 - (h / lmin) * (h / lmin), 0.0, 1.0)) : 1.0;
        r.fiber_velocity = 0.0;
        r.fiber_at_min = 1;
        r.tendon_slack = 1;
    }
    r.tendon_length = mtu_length - r.fiber_length * r.cos_alpha;
    r.tendon_strain = 0.0;
    if (r.tendon_slack) {
        r.fiber_length_norm = p->optimal_fiber_length > 0.0 ? r.fiber_length / p->optimal_fiber_length : 0.0;
        r.fl = hill_flv_active_fl(p, r.fiber_length_norm);
        r.fv = 1.0;
        return r; /* forces stay 0 */
    }
    /* forces */
    hill_flv_fill_forces(p, &r);
    r.tendon_force = r.fiber_force * r.cos_alpha;
    if (r.tendon_force < 0.0) r.tendon_force = 0.0; /* a tendon cannot push (fV < 0 only) */
    return r;
}

/* compliant tendon at a given fibre state: fibre forces and the tendon's own force */
HillFlvResult hill_flv_compliant_eval(const HillFlvParams *p, double fiber_length, double fiber_velocity,
                                      double mtu_length, double activation) {
    HillFlvResult r = {0};
    double h = hill_flv_height(p);
    double lmin = hill_flv_min_fiber_length(p);
    double lts = p->tendon_slack_length;
    r.activation = hill_flv_clamp_activation(p, activation);
    /* geometry */
    r.fiber_length = fiber_length;
    if (!(fiber_length > lmin)) {
        r.fiber_length = lmin;
        r.fiber_at_min = 1;
    }
    r.fiber_velocity = fiber_velocity;
    double sin_alpha = r.fiber_length > 0.0 ? h / r.fiber_length : 0.0;
    r.cos_alpha = sqrt(clampd(1.0 - sin_alpha * sin_alpha, 0.0, 1.0));
    r.tendon_length = mtu_length - r.fiber_length * r.cos_alpha;
    r.tendon_strain = lts > 0.0 ? (r.tendon_length - lts) / lts : 0.0;
    /* fibre forces, tendon force from the tendon curve */
    hill_flv_fill_forces(p, &r);
    r.tendon_force = p->max_isometric_force * hill_flv_tendon_fl(p, r.tendon_strain);
    return r;
}

/* force-balance residual: fibre force along the tendon minus tendon force, N */
static double hill_flv_residual(const HillFlvParams *p, double lm, double lm_prev, double dt_s,
                                double mtu_length, double activation) {
    double v = dt_s > 0.0 ? (lm - lm_prev) / dt_s : 0.0;
    HillFlvResult r = hill_flv_compliant_eval(p, lm, v, mtu_length, activation);
    return r.fiber_force * r.cos_alpha - r.tendon_force;
}

/* backward-Euler fibre-length step (dt <= 0: static equilibrium), solved by bisection */
HillFlvResult hill_flv_compliant_step(const HillFlvParams *p, double fiber_length_prev,
                                      double mtu_length, double activation, double dt_s) {
    double h = hill_flv_height(p);
    double lo = hill_flv_min_fiber_length(p);
    double along_slack = mtu_length - p->tendon_slack_length;
    double hi, lm;
    double dt = dt_s > 0.0 ? dt_s : 0.0;
    /* bracket: at lmin the tendon is most stretched; at or beyond the slack-tendon length
     * (and not shortening) the residual is positive */
    if (along_slack < 0.0) along_slack = 0.0;
    hi = sqrt(along_slack * along_slack + h * h);
    if (dt > 0.0 && fiber_length_prev > hi) hi = fiber_length_prev;
    if (hi < lo) hi = lo;
    if (hill_flv_residual(p, lo, fiber_length_prev, dt, mtu_length, activation) >= 0.0) {
        lm = lo;
    } else if (!(hill_flv_residual(p, hi, fiber_length_prev, dt, mtu_length, activation) > 0.0)) {
        lm = hi; /* unreachable for valid parameters; keeps the result finite */
    } else {
        /* bisection to floating-point resolution: invariant R(lo) < 0 < R(hi) */
        for (int it = 0; it < 200; it++) {
            double mid = 0.5 * (lo + hi);
            if (!(mid > lo) || !(mid < hi)) break;
            if (hill_flv_residual(p, mid, fiber_length_prev, dt, mtu_length, activation) < 0.0) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        lm = hi;
    }
    return hill_flv_compliant_eval(p, lm, dt > 0.0 ? (lm - fiber_length_prev) / dt : 0.0, mtu_length,
                                   activation);
}

/* static fibre length of the compliant MTU */
double hill_flv_compliant_equilibrium(const HillFlvParams *p, double mtu_length, double activation) {
    return hill_flv_compliant_step(p, 0.0, mtu_length, activation, 0.0).fiber_length;
}

/* eq. (3.9) time constant for clamped a and u, s */
static double hill_flv_activation_tau(const HillFlvParams *p, double a, double u) {
    if (u > a) return p->tau_act * (0.5 + 1.5 * a);
    return p->tau_deact / (0.5 + 1.5 * a);
}

/* eq. (3.9); a non-positive time constant (instantaneous model) has no finite rate: 0 */
double hill_flv_activation_rate(const HillFlvParams *p, double activation, double excitation) {
    double a = hill_flv_clamp_activation(p, activation);
    double u = hill_flv_clamp_activation(p, excitation);
    double tau = hill_flv_activation_tau(p, a, u);
    return tau > 0.0 ? (u - a) / tau : 0.0;
}

/* exponential relaxation with a midpoint time constant; never crosses u */
double hill_flv_activation_step(const HillFlvParams *p, double activation, double excitation,
                                double dt_s) {
    double a = hill_flv_clamp_activation(p, activation);
    double u = hill_flv_clamp_activation(p, excitation);
    if (!(dt_s > 0.0)) return a;
    double tau0 = hill_flv_activation_tau(p, a, u);
    if (!(tau0 > 0.0)) return u;
    /* predictor: half step with tau(a_n); a_mid lies between a and u, so the branch is the same */
    double a_mid = u + (a - u) * exp(-0.5 * dt_s / tau0);
    double tau_mid = u > a ? p->tau_act * (0.5 + 1.5 * a_mid) : p->tau_deact / (0.5 + 1.5 * a_mid);
    if (!(tau_mid > 0.0)) return u;
    /* full step with the midpoint time constant */
    return hill_flv_clamp_activation(p, u + (a - u) * exp(-dt_s / tau_mid));
}

/* ---------------------------------------------------------------------------------------------
 * the law's class (muscle_law.h) and its parameter schema
 * ------------------------------------------------------------------------------------------- */

#define HF_NUM(key, field, unit_, scale_, def_, lo_, hi_, flags_, help_)                               \
    {.name = key, .type = SCHEMA_NUMBER, .offset = offsetof(HillFlvParams, field), .unit = unit_,    \
     .scale = scale_, .def = {def_}, .lo = lo_, .hi = hi_, .flags = flags_, .help = help_}

/* scene names of HillFlvParams.tendon_compliant (index = value) */
const char *const hill_flv_tendon_names[HILL_FLV_TENDON_COUNT] = {"rigid", "compliant"};

static const SchemaKey hill_flv_keys[] = {
    HF_NUM("max_isometric_force", max_isometric_force, "N", 0, 1000, 0, 1e5, SCHEMA_LO_OPEN, "maximum isometric force F0"),
    HF_NUM("optimal_fiber_length", optimal_fiber_length, "m", 0, 0.1, 0, 2, SCHEMA_LO_OPEN, "optimal fibre length lopt"),
    {.name = "tendon_slack_length", .type = SCHEMA_NUMBER, .offset = offsetof(HillFlvParams, tendon_slack_length),
     .unit = "m", .def = {0.2}, .lo = 0, .hi = 2, .flags = SCHEMA_AUTO,
     .set_offset = offsetof(HillFlvParams, tendon_slack_auto),
     .help = "tendon slack length lts; auto: the fibre at optimal length at slack_pose_deg"},
    HF_NUM("pennation_deg", pennation_angle, "deg", 0.017453292519943295, 0, 0, 60, 0, "pennation angle at lopt"),
    HF_NUM("max_contraction_velocity", max_contraction_velocity, "optimal lengths/s", 0, 10, 0, 100, SCHEMA_LO_OPEN,
           "maximum shortening velocity vmax"),
    HF_NUM("fl_shape_gamma", fl_gamma, "", 0, 0.45, 0, 10, SCHEMA_LO_OPEN,
           "active force-length Gaussian shape gamma (OpenSim KshapeActive)"),
    HF_NUM("fpe_shape_kpe", fpe_kpe, "", 0, 5.0, 0, 100, SCHEMA_LO_OPEN,
           "passive force-length exponential shape kPE (OpenSim KshapePassive)"),
    HF_NUM("fpe_strain_at_f0", fpe_e0, "", 0, 0.6, 0, 10, SCHEMA_LO_OPEN,
           "passive fibre strain at F0 (OpenSim FmaxMuscleStrain)"),
    HF_NUM("fv_af", fv_af, "", 0, 0.25, 0, 10, SCHEMA_LO_OPEN, "force-velocity shape Af = a/F0 (OpenSim Af)"),
    HF_NUM("fv_flen", fv_flen, "", 0, 1.4, 1, 10, SCHEMA_LO_OPEN,
           "lengthening force asymptote Flen, in F0 (OpenSim Flen)"),
    HF_NUM("fv_ecc_slope_factor", fv_ecc_slope_factor, "", 0, 2.0, 0, 100, SCHEMA_LO_OPEN,
           "c of the eccentric slope c (1 + 1/Af): 2 = Thelen 2003 eq. 7 and OpenSim, 1 = C1 at v = 0"),
    {.name = "fv_activation_scaling", .type = SCHEMA_BOOL, .offset = offsetof(HillFlvParams, fv_activation_scaling),
     .unit = "", .def = {1}, .help = "scale vmax by (0.25 + 0.75 a) (Thelen 2003 eq. 6, OpenSim)"},
    HF_NUM("fv_extrap_threshold", fv_extrap_threshold, "", 0, 0.95, 0, 1, SCHEMA_LO_OPEN,
           "fV is linear in v above threshold x Flen (OpenSim fv_linear_extrap_threshold)"),
    {.name = "tendon", .type = SCHEMA_ENUM, .offset = offsetof(HillFlvParams, tendon_compliant), .unit = "",
     .def = {0}, .values = hill_flv_tendon_names, .nvalues = HILL_FLV_TENDON_COUNT,
     .help = "rigid, or compliant: Thelen's tendon curve, fibre length a state (backward Euler)"},
    HF_NUM("tendon_strain_at_f0", tendon_strain_at_f0, "", 0, 0.04, 0, 1, SCHEMA_LO_OPEN,
           "compliant tendon: tendon strain at F0 (OpenSim FmaxTendonStrain)"),
    HF_NUM("max_pennation_deg", max_pennation, "deg", 0.017453292519943295, 84.26082952273325, 0, 90,
           SCHEMA_LO_OPEN, "largest pennation: sets the shortest fibre (OpenSim maximum_pennation_angle, acos 0.1)"),
    HF_NUM("activation_time_constant", tau_act, "s", 0, 0.015, 0, 10, SCHEMA_LO_OPEN, "activation time constant"),
    HF_NUM("deactivation_time_constant", tau_deact, "s", 0, 0.050, 0, 10, SCHEMA_LO_OPEN, "deactivation time constant"),
    HF_NUM("min_activation", min_activation, "", 0, 0.01, 0, 1, SCHEMA_HI_OPEN, "lower bound of activation"),
};
const SchemaSection hill_flv_params_schema = {
    "model.muscles.*name*.hill_flv", hill_flv_keys, (int)(sizeof hill_flv_keys / sizeof hill_flv_keys[0]),
    "Thelen 2003 Hill-type muscle as OpenSim's Thelen2003Muscle, rigid or compliant tendon (law hill-flv)"};

static void hf_defaults(void *params) { *(HillFlvParams *)params = hill_flv_default_params(); }

static double hf_init(const void *params, double initial_length_m, double excitation, void *state) {
    const HillFlvParams *p = params;
    HillFlvLawState *s = state;
    s->activation = fmax(p->min_activation, excitation);
    /* compliant tendon: start in static equilibrium (fibre at rest) */
    if (p->tendon_compliant) {
        s->fiber_length = hill_flv_compliant_equilibrium(p, initial_length_m, s->activation);
    } else {
        s->fiber_length = hill_flv_rigid(p, initial_length_m, 0.0, s->activation).fiber_length;
    }
    return s->activation;
}

static double hf_step(const void *params, void *state, double length_m, double speed_mps, double excitation,
                      double dt_s, MuscleLawOutput *out) {
    const HillFlvParams *p = params;
    HillFlvLawState *s = state;
    s->activation = hill_flv_activation_step(p, s->activation, excitation, dt_s);
    HillFlvResult r;
    if (p->tendon_compliant) {
        /* backward Euler on the fibre length at the step's path length */
        r = hill_flv_compliant_step(p, s->fiber_length, length_m, s->activation, dt_s);
    } else {
        r = hill_flv_rigid(p, length_m, speed_mps, s->activation);
    }
    s->fiber_length = r.fiber_length;
    out->active_force = r.active_force;
    out->activation = s->activation;
    out->fiber_length = r.fiber_length;
    out->flags =
        (r.fiber_at_min ? MUSCLE_LAW_FIBER_AT_MIN : 0u) | (r.tendon_slack ? MUSCLE_LAW_TENDON_SLACK : 0u);
    return r.tendon_force;
}

static double hf_max_force(const void *params) { return ((const HillFlvParams *)params)->max_isometric_force; }

/* force-length-velocity at this frame with a rigid tendon: F0 fL fV cos(alpha) per unit
 * activation (vmax not scaled by activation, no activation floor) and F0 fPE cos(alpha) */
static void hf_capacity(const void *params, double length_m, double speed_mps, double *active, double *passive) {
    HillFlvParams p = *(const HillFlvParams *)params;
    p.fv_activation_scaling = 0;
    p.min_activation = 0.0;
    HillFlvResult r = hill_flv_rigid(&p, length_m, speed_mps, 1.0);
    *active = r.tendon_slack ? 0.0 : r.active_force * r.cos_alpha;
    *passive = r.tendon_slack ? 0.0 : r.passive_force * r.cos_alpha;
}

static void hf_fiber_lengths(const void *params, double length_m, double *fiber_m, double *tendon_m, double *norm) {
    const HillFlvParams *p = params;
    HillFlvResult r = hill_flv_rigid(p, length_m, 0.0, 0.0);
    *fiber_m = r.fiber_length;
    *tendon_m = r.tendon_length;
    *norm = r.fiber_length_norm;
}

static int hf_slack_is_auto(const void *params) { return ((const HillFlvParams *)params)->tendon_slack_auto; }

/* fibre at lopt: its projection on the path is sqrt(lopt^2 - h^2) = lopt cos(alpha0) */
static double hf_fit_slack(void *params, double length_m) {
    HillFlvParams *p = params;
    double h = hill_flv_height(p), lopt = p->optimal_fiber_length;
    double lts = length_m - sqrt(fmax(lopt * lopt - h * h, 0.0));
    if (!(lts > 0.0)) return -1.0;
    p->tendon_slack_length = lts;
    return lts;
}

const MuscleLawClass muscle_law_hill_flv = {
    .name = "hill-flv",
    .section = "hill_flv",
    .params_schema = &hill_flv_params_schema,
    .params_size = sizeof(HillFlvParams),
    .state_size = sizeof(HillFlvLawState),
    .drive = MUSCLE_DRIVE_EXCITATION,
    .defaults = hf_defaults,
    .init = hf_init,
    .step = hf_step,
    .drive_for = muscle_law_drive_is_excitation,
    .capacity = hf_capacity,
    .max_force = hf_max_force,
    .fiber_lengths = hf_fiber_lengths,
    .slack_is_auto = hf_slack_is_auto,
    .fit_slack = hf_fit_slack,
};
