/* law_hill_flv: Thelen 2003 / OpenSim Thelen2003Muscle musculotendon unit, pure functions;
 * equations and sources in law_hill_flv.c. The law's class for the registry is
 * muscle_law_hill_flv (muscle_law.h). */
#ifndef ELBOW_LAW_HILL_FLV_H
#define ELBOW_LAW_HILL_FLV_H

struct MuscleLawClass;


typedef struct {
    double max_isometric_force;      /* F0, N */
    double optimal_fiber_length;     /* lopt, m */
    double tendon_slack_length;      /* lts, m */
    int tendon_slack_auto;           /* 1: the scene said `auto`: lts is fitted (model_check.h) */
    double pennation_angle;          /* alpha0, pennation at lopt, rad */
    double max_contraction_velocity; /* vmax, optimal fibre lengths per second, 1/s */
    double fl_gamma;                 /* Gaussian active force-length shape gamma (KshapeActive), - */
    double fpe_kpe;                  /* passive force-length exponential shape kPE (KshapePassive), - */
    double fpe_e0;                   /* passive fibre strain at F0 (FmaxMuscleStrain), - */
    double fv_af;                    /* Hill force-velocity shape Af = a/F0 = b/vmax (Af), - */
    double fv_flen;                  /* asymptotic normalised lengthening force Flen, - */
    double fv_ecc_slope_factor;      /* c of the eccentric branch's c (1 + 1/Af): 2 = Thelen 2003 eq. 7
                                        and OpenSim (default), 1 makes fV C1 at v = 0, - */
    int fv_activation_scaling;       /* nonzero (default): vmax scaled by (0.25 + 0.75 a) as Thelen 2003
                                        eq. 6 and OpenSim */
    double fv_extrap_threshold;      /* fV is linear in v beyond f = threshold x Flen when lengthening
                                        (OpenSim fv_linear_extrap_threshold, 0.95), - */
    double tendon_strain_at_f0;      /* tendon strain at F0 (FmaxTendonStrain), compliant tendon only, - */
    int tendon_compliant;            /* 0 = rigid tendon (default), 1 = Thelen's compliant tendon with
                                        the fibre length as a state */
    double max_pennation;            /* largest pennation angle (sets the shortest fibre), rad; OpenSim
                                        maximum_pennation_angle acos(0.1) */
    double tau_act;                  /* activation time constant, s */
    double tau_deact;                /* deactivation time constant, s */
    double min_activation;           /* lower bound of activation (and of the excitation used), - */
} HillFlvParams;

typedef struct {
    double tendon_force;        /* force along the path, F0 (a fL fV + fPE) cos(alpha), N */
    double fiber_force;         /* force along the fibre, F0 (a fL fV + fPE), N */
    double active_force;        /* F0 a fL fV, N */
    double passive_force;       /* F0 fPE, N */
    double fiber_length;        /* lm, m */
    double fiber_length_norm;   /* lm / lopt, - */
    double fiber_velocity;      /* dlm/dt, m/s, + = lengthening */
    double fiber_velocity_norm; /* dlm/dt / (vmax_eff lopt), - (vmax_eff = vmax, or scaled by activation) */
    double tendon_length;       /* Lmtu - lm cos(alpha), m */
    double tendon_strain;       /* (tendon_length - lts) / lts, - (0 for the rigid tendon) */
    double cos_alpha;           /* cosine of the current pennation angle, - */
    double fl;                  /* active force-length multiplier, - */
    double fv;                  /* force-velocity multiplier, - */
    double fpe;                 /* passive force-length multiplier, - */
    double activation;          /* activation used (clamped to [min_activation, 1]), - */
    int fiber_at_min;           /* nonzero: fibre held at its minimum length (geometry limit) */
    int tendon_slack;           /* rigid tendon: nonzero when the MTU is shorter than the tendon
                                   slack length plus the shortest fibre's projection, so the
                                   tendon is slack and every force is 0 */
} HillFlvResult;

/* scene values of the `tendon` key (index = HillFlvParams.tendon_compliant): rigid, compliant */
#define HILL_FLV_TENDON_COUNT 2
extern const char *const hill_flv_tendon_names[HILL_FLV_TENDON_COUNT];

/* Thelen 2003 curve constants, OpenSim Muscle defaults for F0/lopt/lts/vmax (1000 N, 0.1 m,
 * 0.2 m, 10 lopt/s), alpha0 = 0, OpenSim Thelen2003Muscle activation constants. The caller fills
 * the per-muscle fields (and arm26 overrides, see muscle.c) from elbow-muscles.csv. */
HillFlvParams hill_flv_default_params(void);

/* fL(lm~) = exp(-(lm~ - 1)^2 / gamma) */
double hill_flv_active_fl(const HillFlvParams *p, double lm_norm);
/* fPE(lm~) = (exp(kPE (lm~ - 1)/e0) - 1) / (exp(kPE) - 1) for lm~ > 1, else 0 */
double hill_flv_passive_fl(const HillFlvParams *p, double lm_norm);
/* fV(v~), v~ = fibre lengthening velocity / vmax_eff (negative = shortening); OpenSim's Thelen
 * curve: Hill hyperbola when shortening, hyperbola towards Flen when lengthening, linear
 * extrapolation below f = 0 (v~ < -1, negative) and above f = threshold x Flen */
double hill_flv_fv(const HillFlvParams *p, double v_norm);
/* Thelen tendon force-strain: exponential toe to 0.33 F0, then linear; 1 at tendon_strain_at_f0 */
double hill_flv_tendon_fl(const HillFlvParams *p, double tendon_strain);
/* minimum fibre length: max(0.01 lopt, h / sin(max_pennation)), h = lopt sin(alpha0), m */
double hill_flv_min_fiber_length(const HillFlvParams *p);

/* rigid tendon: lm = sqrt((Lmtu - lts)^2 + h^2), cos(alpha) = (Lmtu - lts)/lm,
 * dlm/dt = v_mtu cos(alpha); mtu_velocity in m/s (+ = lengthening). A tendon that would be
 * shorter than its slack length (Lmtu < lts + lmin cos(alpha at lmin)) is slack: zero force
 * (tendon_slack set, fibre reported at lmin). */
HillFlvResult hill_flv_rigid(const HillFlvParams *p, double mtu_length, double mtu_velocity,
                             double activation);
/* compliant tendon, evaluated at a given fibre state (no force balance imposed) */
HillFlvResult hill_flv_compliant_eval(const HillFlvParams *p, double fiber_length, double fiber_velocity,
                                      double mtu_length, double activation);
/* compliant tendon: static (v = 0) fibre length where fibre force along the tendon equals the
 * tendon force, m */
double hill_flv_compliant_equilibrium(const HillFlvParams *p, double mtu_length, double activation);
/* compliant tendon: one backward-Euler step of the fibre length (the state) from
 * fiber_length_prev over dt, at the end-of-step MTU length; result.fiber_length is the new state.
 * dt <= 0 returns the static equilibrium. */
HillFlvResult hill_flv_compliant_step(const HillFlvParams *p, double fiber_length_prev,
                                      double mtu_length, double activation, double dt_s);

/* da/dt = (u - a)/tau, tau = tau_act (0.5 + 1.5 a) if u > a else tau_deact / (0.5 + 1.5 a),
 * a and u clamped to [min_activation, 1]; 1/s */
double hill_flv_activation_rate(const HillFlvParams *p, double activation, double excitation);
/* one activation step (exponential relaxation with a midpoint time constant: second order,
 * never overshoots u, stable for any dt); returns the new activation in [min_activation, 1] */
double hill_flv_activation_step(const HillFlvParams *p, double activation, double excitation,
                                double dt_s);

/* simulator state of a hill-flv muscle (MuscleState.law.hill_flv): the activation, and with a
 * compliant tendon the fibre length (backward Euler, hill_flv_compliant_step) */
typedef struct {
    double activation;   /* 0..1, in [min_activation, 1] */
    double fiber_length; /* [m] compliant tendon: the fibre length state; rigid: last fibre length */
} HillFlvLawState;

/* the registry class (muscle_law.h): law "hill-flv", block "hill_flv", driven by excitation */
extern const struct MuscleLawClass muscle_law_hill_flv;

#endif
