/* law_degroote: De Groote et al. 2016 musculotendon unit, pure functions; equations, constants
 * and the citation in law_degroote.c. The law's class for the registry is muscle_law_degroote
 * (muscle_law.h): law "degroote", block "degroote", driven by excitation.
 *
 * Normalised quantities: lm~ = lm / lopt, v~ = (dlm/dt) / (vmax lopt) (> 0 lengthening),
 * lT~ = lT / lts, forces / F0. */
#ifndef ELBOW_LAW_DEGROOTE_H
#define ELBOW_LAW_DEGROOTE_H

struct MuscleLawClass;

typedef struct {
    double max_isometric_force;      /* F0, N */
    double optimal_fiber_length;     /* lopt, m */
    double tendon_slack_length;      /* lts, m */
    double pennation_angle;          /* alpha0, pennation at lopt, rad */
    double max_contraction_velocity; /* vmax, optimal fibre lengths per second, 1/s */
    double passive_strain_at_one;    /* e0: fibre strain where fPE = 1, - */
    double tendon_strain_at_one;     /* tendon strain where fT = 1 (sets kT), - */
    double tau_act;                  /* activation time constant tau_a, s */
    double tau_deact;                /* deactivation time constant tau_d, s */
    double activation_smoothing;     /* b of the tanh switch between tau_a and tau_d, - */
    double min_activation;           /* lower bound of activation (and of the excitation used), - */
    int tendon_slack_auto;           /* 1: the scene said `auto`: lts is fitted (model_check.h) */
} DeGrooteParams;

typedef struct {
    double tendon_force;        /* force along the path, max(0, F0 (a fL fV + fPE) cos(alpha)), N */
    double fiber_force;         /* F0 (a fL fV + fPE), N */
    double active_force;        /* F0 a fL fV, N */
    double passive_force;       /* F0 fPE, N */
    double fiber_length;        /* lm, m */
    double fiber_length_norm;   /* lm~, - */
    double fiber_velocity;      /* dlm/dt, m/s, + = lengthening */
    double fiber_velocity_norm; /* v~, - */
    double cos_alpha;           /* cosine of the pennation angle, - */
    double fl, fv, fpe;         /* curve multipliers, - */
    double activation;          /* activation used, clamped to [min_activation, 1], - */
    int slack;                  /* nonzero: MTU shorter than the tendon slack length, no force */
} DeGrooteResult;

/* paper constants (tau_a 15 ms, tau_d 60 ms, b 10, e0 0.6), OpenSim's DeGrooteFregly2016Muscle
 * tendon strain 0.049, OpenSim Muscle geometry defaults (1000 N, 0.1 m, 0.2 m, 0 rad, 10 lopt/s) */
DeGrooteParams degroote_default_params(void);

/* active force-length: sum of three Gaussian-like curves b1 exp(-(lm~ - b2)^2 / (2 (b3 + b4 lm~)^2)) */
double degroote_active_fl(double lm_norm);
/* passive force-length (exp(kPE (lm~ - 1)/e0) - 1) / (exp(kPE) - 1), kPE = 4; 0 at lm~ = 1, 1 at 1 + e0,
 * slightly negative below lm~ = 1 (as published) */
double degroote_passive_fl(const DeGrooteParams *p, double lm_norm);
/* force-velocity d1 ln(d2 v~ + d3 + sqrt((d2 v~ + d3)^2 + 1)) + d4 (= d1 asinh(d2 v~ + d3) + d4) */
double degroote_fv(double v_norm);
/* inverse of degroote_fv: v~ = (sinh((f - d4)/d1) - d3)/d2 */
double degroote_fv_inverse(double fv);
/* tendon stiffness kT = ln((1 + c3)/c1) / (1 + tendon_strain_at_one - c2), - */
double degroote_tendon_kt(const DeGrooteParams *p);
/* tendon force-length c1 exp(kT (lT~ - c2)) - c3 */
double degroote_tendon_fl(const DeGrooteParams *p, double lt_norm);
/* its inverse: lT~ = ln((fT + c3)/c1)/kT + c2 */
double degroote_tendon_fl_inverse(const DeGrooteParams *p, double ft);

/* rigid tendon: lm = sqrt((Lmtu - lts)^2 + h^2), h = lopt sin(alpha0), cos(alpha) = (Lmtu - lts)/lm,
 * dlm/dt = v_mtu cos(alpha); Lmtu <= lts: slack, no force */
DeGrooteResult degroote_rigid(const DeGrooteParams *p, double mtu_length, double mtu_velocity, double activation);
/* compliant tendon, De Groote's formulation with the normalised tendon force fT as the state:
 * lT = lts fT^-1(state), lm cos(alpha) = Lmtu - lT, and the fibre velocity that balances the
 * forces, v~ = fV^-1((fT / cos(alpha) - fPE) / (a fL)) (needs a fL > 0). Evaluation only: the
 * simulator uses the rigid tendon and integrates no tendon state. */
DeGrooteResult degroote_compliant_eval(const DeGrooteParams *p, double mtu_length, double norm_tendon_force,
                                       double activation);

/* da/dt = (e - a) [f / (tau_a (0.5 + 1.5 a)) + (1 - f)(0.5 + 1.5 a) / tau_d], f = (1 + tanh(b (e - a)))/2,
 * a and e clamped to [min_activation, 1]; 1/s */
double degroote_activation_rate(const DeGrooteParams *p, double activation, double excitation);
/* one step: exponential relaxation towards e with the rate coefficient taken at the midpoint of
 * the step (second order, never overshoots e, stable for any dt) */
double degroote_activation_step(const DeGrooteParams *p, double activation, double excitation, double dt_s);

/* simulator state of a degroote muscle (MuscleState.law.degroote): rigid tendon, activation only */
typedef struct {
    double activation; /* 0..1 */
} DeGrooteLawState;

extern const struct MuscleLawClass muscle_law_degroote;

#endif
