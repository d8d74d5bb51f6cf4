/* Tests for src/muscle.c, written from the physics: closed forms, knots of the curves, Hill's
 * hyperbola, known triangles, and independent integrations written out here.
 *
 * Sign convention everywhere: velocity > 0 = lengthening.
 */
#include "test.h"

#include "muscle.h"

#include <math.h>
#include <string.h>

/* ---------------------------------------------------------------------------------------------
 * helpers
 * ------------------------------------------------------------------------------------------- */

/* the arm muscle of the Limb Stiffness example: L_rest 0.33534 m, Lwidth 0.10 m */
static LinearHillParams arm_params(void) {
    LinearHillParams p = linear_hill_default_params();
    p.rest_length = 0.33534;
    p.l_width = 0.10;
    return p;
}

/* time (s) at which a sampled rising/falling series first crosses `level`, linear interpolation;
 * samples y[i] at t = i*dt; returns -1 if never */
static double crossing_time(const double *y, int n, double dt, double level) {
    for (int i = 1; i < n; i++) {
        if ((y[i - 1] - level) * (y[i] - level) <= 0.0 && y[i] != y[i - 1]) {
            return dt * ((i - 1) + (level - y[i - 1]) / (y[i] - y[i - 1]));
        }
    }
    return -1.0;
}

/* ---------------------------------------------------------------------------------------------
 * 1. linear-Hill muscle
 * ------------------------------------------------------------------------------------------- */

/* defaults are the Limb Stiffness arm values; unset rest length comes from the geometry */
static int test_lh_defaults(void) {
    LinearHillParams p = linear_hill_default_params();
    ENSURE(p.kse == 1000.0 && p.kpe == 200.0 && p.damping_b == 120.0 && p.max_tension == 100.0);
    ENSURE(p.st_x_offset == -0.040 && p.st_amplitude == 1000.0 && p.st_steepness == 150.0);
    ENSURE(p.st_y_offset == 0.0 && p.st_use_limits);
    ENSURE(p.st_lower_limit == -0.100 && p.st_lower_output == 0.0);
    ENSURE(p.st_upper_limit == 0.0 && p.st_upper_output == 1000.0);
    ENSURE(p.rest_length == 0.0 && p.l_width == 0.0);
    LinearHillParams q = linear_hill_with_rest_length(p, 0.4);
    ENSURE_NEAR(q.rest_length, 0.4, 1e-15);
    ENSURE_NEAR(q.l_width, 0.12, 1e-15);
    /* set values are kept */
    LinearHillParams r = linear_hill_with_rest_length(arm_params(), 0.5);
    ENSURE(r.rest_length == 0.33534 && r.l_width == 0.10);
    ENSURE_NEAR(linear_hill_time_constant(&p), 0.1, 1e-15);
    LinearHillState s = linear_hill_init_state(0.3);
    ENSURE(s.tension_internal == 0.0 && s.length_prev == 0.3);
    return 0;
}

/* isometric hold: the Euler iteration settles on (Kpe x + A)/(1 + Kpe/Kse) */
static int test_lh_isometric_steady_state(void) {
    LinearHillParams p = arm_params();
    const double dt = 0.001;
    const double x = 0.01, v_in = -0.073;
    double len = p.rest_length + x;
    LinearHillState s = linear_hill_init_state(len);
    double t_out = 0.0;
    for (int i = 0; i < 5000; i++) t_out = linear_hill_step(&p, &s, len, v_in, dt);
    /* expected by hand: TL = 1 - (0.01/0.1)^2, ST from the sigmoid */
    double tl = 1.0 - (x / 0.10) * (x / 0.10);
    double st = 1000.0 / (1.0 + exp(150.0 * (-0.040 - v_in)));
    double a = tl * st;
    double t_ss = (200.0 * x + a) / (1.0 + 200.0 / 1000.0);
    ENSURE_REL(t_out, t_ss, 1e-6);
    ENSURE_REL(s.tension_internal, t_ss, 1e-6);
    ENSURE_REL(linear_hill_isometric_tension(&p, x, a), t_ss, 1e-12);
    /* the rate vanishes at the closed-form steady state */
    ENSURE_NEAR(linear_hill_tension_rate(&p, t_ss, x, 0.0, a), 0.0, 1e-9);
    return 0;
}

/* step response: 1 - 1/e of the final tension at t = B/(Kse + Kpe) = 0.1 s */
static int test_lh_time_constant(void) {
    LinearHillParams p = arm_params();
    const double dt = 0.001;
    enum { N = 1000 };
    static double tens[N + 1];
    double len = p.rest_length;
    LinearHillState s = linear_hill_init_state(len);
    tens[0] = 0.0;
    for (int i = 1; i <= N; i++) tens[i] = linear_hill_step(&p, &s, len, -0.073, dt);
    double a = linear_hill_stimulus_tension(&p, -0.073);
    double t_ss = linear_hill_isometric_tension(&p, 0.0, a);
    double t63 = crossing_time(tens, N + 1, dt, (1.0 - exp(-1.0)) * t_ss);
    ENSURE_NEAR(linear_hill_time_constant(&p), 120.0 / 1200.0, 1e-15);
    ENSURE_NEAR(t63, 0.1, 0.001);
    return 0;
}

/* output clamp at 0 and MaxTension while T_int stays unclamped */
static int test_lh_output_clamp(void) {
    LinearHillParams p = arm_params();
    const double dt = 0.001;
    /* saturated drive: above the upper limit ST = 1000 N, T_ss = 1000/1.2 = 833 N */
    double len = p.rest_length;
    LinearHillState s = linear_hill_init_state(len);
    double t = 0.0;
    for (int i = 0; i < 3000; i++) t = linear_hill_step(&p, &s, len, 0.010, dt);
    ENSURE(t == 100.0);
    ENSURE_REL(s.tension_internal, 1000.0 / 1.2, 1e-6);
    /* slack: shortened 5 cm with no drive, T_ss = 200 (-0.05)/1.2 < 0 */
    len = p.rest_length - 0.05;
    s = linear_hill_init_state(len);
    for (int i = 0; i < 3000; i++) t = linear_hill_step(&p, &s, len, -0.150, dt);
    ENSURE(t == 0.0);
    ENSURE_REL(s.tension_internal, 200.0 * -0.05 / 1.2, 1e-6);
    /* the clamp itself */
    ENSURE(linear_hill_output_tension(&p, -3.0) == 0.0);
    ENSURE(linear_hill_output_tension(&p, 42.0) == 42.0);
    ENSURE(linear_hill_output_tension(&p, 150.0) == 100.0);
    return 0;
}

/* inverted parabola: 1 at rest, 0 at +/- width, 0.75 at half width */
static int test_lh_length_tension(void) {
    LinearHillParams p = arm_params();
    double l0 = p.rest_length, w = p.l_width;
    ENSURE_NEAR(linear_hill_length_tension(&p, l0), 1.0, 1e-15);
    ENSURE_NEAR(linear_hill_length_tension(&p, l0 + w), 0.0, 1e-12);
    ENSURE_NEAR(linear_hill_length_tension(&p, l0 - w), 0.0, 1e-12);
    ENSURE_NEAR(linear_hill_length_tension(&p, l0 + 0.5 * w), 0.75, 1e-12);
    ENSURE_NEAR(linear_hill_length_tension(&p, l0 - 0.5 * w), 0.75, 1e-12);
    ENSURE(linear_hill_length_tension(&p, l0 + 2.0 * w) == 0.0);
    ENSURE(linear_hill_length_tension(&p, l0 - 1.5 * w) == 0.0);
    /* zero width (unset) must not divide by zero */
    p.l_width = 0.0;
    ENSURE(linear_hill_length_tension(&p, l0) == 1.0);
    ENSURE(linear_hill_length_tension(&p, l0 + 0.01) == 0.0);
    return 0;
}

/* sigmoid at -73 mV and AnimatLab's strict limits */
static int test_lh_stimulus_tension(void) {
    LinearHillParams p = arm_params();
    /* by hand: 150 /V * (-0.040 + 0.073) V = 4.95; 1000/(1 + e^4.95) */
    double expect = 1000.0 / (1.0 + exp(4.95));
    ENSURE_REL(linear_hill_stimulus_tension(&p, -0.073), expect, 1e-12);
    ENSURE_NEAR(linear_hill_stimulus_tension(&p, -0.073), 7.03, 0.01);
    ENSURE_NEAR(linear_hill_stimulus_tension(&p, -0.068), 14.77, 0.01);
    /* exactly on the limits the sigmoid still applies (strict comparisons) */
    ENSURE_REL(linear_hill_stimulus_tension(&p, -0.100), 1000.0 / (1.0 + exp(9.0)), 1e-12);
    ENSURE_NEAR(linear_hill_stimulus_tension(&p, -0.100), 0.12, 0.005);
    ENSURE_REL(linear_hill_stimulus_tension(&p, 0.0), 1000.0 / (1.0 + exp(-6.0)), 1e-12);
    /* beyond them, the limit outputs */
    ENSURE(linear_hill_stimulus_tension(&p, -0.1000001) == 0.0);
    ENSURE(linear_hill_stimulus_tension(&p, -0.150) == 0.0);
    ENSURE(linear_hill_stimulus_tension(&p, 0.0000001) == 1000.0);
    ENSURE(linear_hill_stimulus_tension(&p, 5.0) == 1000.0);
    /* limits off: the sigmoid everywhere, no overflow far from the centre */
    p.st_use_limits = 0;
    ENSURE_REL(linear_hill_stimulus_tension(&p, -0.150), 1000.0 / (1.0 + exp(16.5)), 1e-12);
    ENSURE(linear_hill_stimulus_tension(&p, -100.0) == 0.0);
    ENSURE_NEAR(linear_hill_stimulus_tension(&p, 100.0), 1000.0, 1e-9);
    /* a negative y offset is clamped at zero */
    p.st_y_offset = -0.13;
    ENSURE(linear_hill_stimulus_tension(&p, -0.150) == 0.0);
    ENSURE_REL(linear_hill_stimulus_tension(&p, -0.040), 500.0 - 0.13, 1e-12);
    return 0;
}

/* the rate law term by term, and the analytic-velocity variant */
static int test_lh_rate_and_velocity(void) {
    LinearHillParams p = arm_params();
    /* (Kse/B)[Kpe x + B v - (1 + Kpe/Kse) T + A] by hand */
    double r = linear_hill_tension_rate(&p, 3.0, 0.02, -0.1, 5.0);
    double expect = (1000.0 / 120.0) * (200.0 * 0.02 + 120.0 * -0.1 - 1.2 * 3.0 + 5.0);
    ENSURE_REL(r, expect, 1e-12);
    /* a constant-speed ramp: backward difference = exact speed, so both steps agree */
    const double dt = 0.001, c = 0.02;
    double l0 = p.rest_length - 0.01;
    LinearHillState s1 = linear_hill_init_state(l0), s2 = linear_hill_init_state(l0);
    for (int i = 1; i <= 500; i++) {
        double len = l0 + c * dt * i;
        double t1 = linear_hill_step(&p, &s1, len, -0.073, dt);
        double t2 = linear_hill_step_v(&p, &s2, len, c, -0.073, dt);
        ENSURE_NEAR(t1, t2, 1e-9);
    }
    ENSURE(s2.length_prev == l0 + c * dt * 500);
    /* the damper term: one step with v differs by Kse v dt from one with v = 0 */
    LinearHillState a = linear_hill_init_state(p.rest_length), b = a;
    a.tension_internal = b.tension_internal = 10.0;
    linear_hill_step_v(&p, &a, p.rest_length, 0.01, -0.073, dt);
    linear_hill_step_v(&p, &b, p.rest_length, 0.0, -0.073, dt);
    ENSURE_NEAR(a.tension_internal - b.tension_internal, 1000.0 * 0.01 * dt, 1e-12);
    return 0;
}

/* 27 nA into the arm motor neuron, through ST, into an isometric muscle at rest length.
 * AnimatLab timing: 0.2 ms ticks; every 5th tick the physics step runs first (the muscle uses
 * the voltage the adapter wrote after the previous physics step; initial Vm = -0.15 V), the
 * adapter then copies the neuron voltage, and the neuron steps last.
 * Reference quick check: 0.42 / 1.75 / 5.22 / 5.85 N at 0.1 / 0.2 / 0.5 / 1 s. This
 * reproduction gives 0.426 / 1.763 / 5.219 / 5.852 N: within 1.4 %; the small differences at
 * 0.1-0.2 s (where the rise is steep, ~13 N/s) correspond to ~0.5 ms of timing, i.e. where in the
 * tick the adapter samples the neuron, plus AnimatLab's single-precision floats and the reference
 * values being quoted to two decimals. The steady state is exact: ST(-73 mV)/1.2 = 5.8615 N. */
static int test_lh_end_to_end_neuron(void) {
    LinearHillParams mp = arm_params();
    NeuronParams np = neuron_default_params();
    NeuronState ns = neuron_init_state();
    LinearHillState ms = linear_hill_init_state(mp.rest_length);
    const double dt_n = NEURON_DEFAULT_DT_S, dt_m = LINEAR_HILL_DEFAULT_DT_S;
    const double probe_t[4] = {0.1, 0.2, 0.5, 1.0};
    const double probe_ref[4] = {0.42, 1.75, 5.22, 5.85};
    double vm = -0.15, tension = 0.0;
    int probe = 0;
    for (int k = 1; k <= 15000; k++) { /* 3 s */
        if (k % 5 == 0) {
            tension = linear_hill_step(&mp, &ms, mp.rest_length, vm, dt_m);
            vm = neuron_membrane_voltage(&np, &ns);
        }
        neuron_step(&np, &ns, 27.0, dt_n);
        if (probe < 4 && k == (int)lround(probe_t[probe] / dt_n)) {
            ENSURE_REL(tension, probe_ref[probe], 0.03);
            probe++;
        }
    }
    ENSURE(probe == 4);
    double t_ss = (1000.0 / (1.0 + exp(150.0 * (-0.040 + 0.073)))) / 1.2;
    ENSURE_NEAR(t_ss, 5.86, 0.005);
    ENSURE_REL(tension, t_ss, 1e-4);
    return 0;
}


/* forward-Euler stability of the tension (eq. 1.1 at fixed length, velocity and drive): the
 * bound from linear_hill_stability() against the iteration of the law itself. Just below the
 * bound the deviation from the isometric tension decays; just above it grows without end. */
static void lh_deviation_after(const LinearHillParams *p, double dt, int steps, double *dev0, double *dev) {
    double L = p->rest_length + 0.01; /* stretched 1 cm, passive (voltage far below the curve) */
    LinearHillState s = linear_hill_init_state(L);
    double t_iso = linear_hill_isometric_tension(p, 0.01, 0.0);
    s.tension_internal = t_iso + 10.0; /* 10 N off the steady state */
    *dev0 = fabs(s.tension_internal - t_iso);
    for (int i = 0; i < steps; i++) linear_hill_step_v(p, &s, L, 0.0, -1.0, dt);
    *dev = fabs(s.tension_internal - t_iso);
}

static int test_lh_stability_bound(void) {
    const double kses[] = {1000.0, 1e7, 5e4}, kpes[] = {200.0, 0.0, 3e4}, bs[] = {120.0, 120.0, 10.0};
    for (int c = 0; c < 3; c++) {
        LinearHillParams p = arm_params();
        p.kse = kses[c];
        p.kpe = kpes[c];
        p.damping_b = bs[c];
        double dt = 0.001;
        LinearHillStability st = linear_hill_stability(&p, dt);
        /* the closed forms: eigenvalue -(Kse + Kpe)/B, stable iff dt (Kse + Kpe)/B < 2 */
        ENSURE_REL(st.euler_factor, dt * (p.kse + p.kpe) / p.damping_b, 1e-14);
        ENSURE_REL(st.max_stable_dt, 2.0 * p.damping_b / (p.kse + p.kpe), 1e-14);
        ENSURE_REL(st.max_stable_kse, 2.0 * p.damping_b / dt - p.kpe, 1e-14);
        /* the iteration: 0.99 of the bound decays, 1.01 grows (|1 - f| = 0.98 vs 1.02 per step) */
        double d0, d;
        lh_deviation_after(&p, 0.99 * st.max_stable_dt, 3000, &d0, &d);
        ENSURE(d0 > 0.0);
        ENSURE(d < 1e-6 * d0);
        lh_deviation_after(&p, 1.01 * st.max_stable_dt, 3000, &d0, &d);
        ENSURE(d > 1e6 * d0);
        /* the same with the stiffness at the largest stable kse for this dt (when there is one) */
        if (st.max_stable_kse > 0.0) {
            LinearHillParams q = p;
            q.kse = st.max_stable_kse * 0.99 - 0.01 * p.kpe; /* factor 0.99 */
            ENSURE(linear_hill_stability(&q, dt).euler_factor < 2.0);
            lh_deviation_after(&q, dt, 3000, &d0, &d);
            ENSURE(d < 1e-6 * d0);
            q.kse = st.max_stable_kse * 1.01 + 0.01 * p.kpe; /* factor 1.01 */
            ENSURE(linear_hill_stability(&q, dt).euler_factor > 2.0);
            lh_deviation_after(&q, dt, 3000, &d0, &d);
            ENSURE(d > 1e6 * d0);
        }
    }
    /* a non-finite state propagates as NaN to the output tension (the simulator's fault check
     * sees it); it is never clamped to a bound */
    LinearHillParams p = arm_params();
    ENSURE(isnan(linear_hill_output_tension(&p, NAN)));
    ENSURE(isnan(linear_hill_stimulus_tension(&p, NAN)));
    ENSURE(isnan(linear_hill_length_tension(&p, NAN)));
    HillFlvParams h = hill_flv_default_params();
    ENSURE(isnan(hill_flv_rigid(&h, 0.3, 0.0, NAN).tendon_force));
    ENSURE(isnan(hill_flv_rigid(&h, NAN, 0.0, 0.5).tendon_force));
    return 0;
}

/* ---------------------------------------------------------------------------------------------
 * 2. neuron
 * ------------------------------------------------------------------------------------------- */

/* steady voltage = rest + I R */
static int test_neuron_steady_state(void) {
    NeuronParams p = neuron_default_params();
    ENSURE(p.rest_potential_mV == -100.0 && p.time_constant_ms == 100.0);
    ENSURE(p.relative_size == 1.0 && p.threshold_mV == 50.0);
    ENSURE_NEAR(neuron_steady_potential_mV(&p, 27.0), -73.0, 1e-12);
    ENSURE_NEAR(neuron_steady_potential_mV(&p, 32.0), -68.0, 1e-12);
    const double currents[2] = {27.0, 32.0}, expect[2] = {-73.0, -68.0};
    for (int c = 0; c < 2; c++) {
        NeuronState s = neuron_init_state();
        double v = 0.0;
        for (int i = 0; i < 10000; i++) v = neuron_step(&p, &s, currents[c], NEURON_DEFAULT_DT_S); /* 2 s */
        ENSURE_NEAR(neuron_potential_mV(&p, &s), expect[c], 1e-6);
        ENSURE_NEAR(v, expect[c] / 1000.0, 1e-9);
        ENSURE(!neuron_above_threshold(&p, &s));
    }
    /* a bigger cell has a lower input resistance: R = 1 MOhm / size */
    p.relative_size = 2.0;
    ENSURE_NEAR(neuron_steady_potential_mV(&p, 27.0), -86.5, 1e-12);
    /* the threshold check fires when the non-spiking assumption breaks */
    p.relative_size = 1.0;
    NeuronState s = neuron_init_state();
    for (int i = 0; i < 10000; i++) neuron_step(&p, &s, 200.0, NEURON_DEFAULT_DT_S);
    ENSURE(neuron_above_threshold(&p, &s));
    return 0;
}

/* 63.2 % of the final step at t = tau */
static int test_neuron_time_constant(void) {
    NeuronParams p = neuron_default_params();
    NeuronState s = neuron_init_state();
    for (int i = 0; i < 500; i++) neuron_step(&p, &s, 27.0, NEURON_DEFAULT_DT_S); /* 100 ms */
    ENSURE_REL(s.E_mV / 27.0, 1.0 - exp(-1.0), 1e-12);
    ENSURE_NEAR(s.E_mV / 27.0, 0.632, 0.001);
    return 0;
}

/* the exponential step is exact: the same state whatever the subdivision */
static int test_neuron_dt_independence(void) {
    NeuronParams p = neuron_default_params();
    NeuronState a = neuron_init_state(), b = a, c = a;
    for (int i = 0; i < 1000; i++) neuron_step(&p, &a, 32.0, 0.0001);
    for (int i = 0; i < 10; i++) neuron_step(&p, &b, 32.0, 0.010);
    neuron_step(&p, &c, 32.0, 0.100);
    ENSURE_NEAR(a.E_mV, c.E_mV, 1e-10);
    ENSURE_NEAR(b.E_mV, c.E_mV, 1e-10);
    ENSURE_REL(c.E_mV, 32.0 * (1.0 - exp(-1.0)), 1e-12);
    /* decay from a charged state, with zero current, is pure exponential */
    neuron_step(&p, &c, 0.0, 0.2);
    ENSURE_REL(c.E_mV, 32.0 * (1.0 - exp(-1.0)) * exp(-2.0), 1e-12);
    /* membrane voltage in volts */
    ENSURE_NEAR(neuron_membrane_voltage(&p, &c), (-100.0 + c.E_mV) / 1000.0, 1e-15);
    /* dt = 0 changes nothing */
    double e = c.E_mV;
    neuron_step(&p, &c, 50.0, 0.0);
    ENSURE(c.E_mV == e);
    return 0;
}

/* the simulator's step with the decay factor computed once (neuron_decay, neuron_step_decay) is
 * neuron_step bit for bit, for any tau (tau <= 0: the jump to the steady state) */
static int test_neuron_precomputed_decay(void) {
    const double taus[] = {100.0, 3.7, 1e9, 0.0, -1.0}, dts[] = {0.001, 0.0002, 0.05};
    for (int a = 0; a < 5; a++)
        for (int b = 0; b < 3; b++) {
            NeuronParams p = neuron_default_params();
            p.time_constant_ms = taus[a];
            p.relative_size = 1.7;
            NeuronState x = neuron_init_state(), y = x;
            double decay = neuron_decay(&p, dts[b]);
            for (int i = 0; i < 300; i++) {
                double I = 40.0 * sin(0.1 * i);
                double vx = neuron_step(&p, &x, I, dts[b]), vy = neuron_step_decay(&p, &y, I, decay);
                ENSURE(memcmp(&x.E_mV, &y.E_mV, sizeof x.E_mV) == 0 && memcmp(&vx, &vy, sizeof vx) == 0);
            }
        }
    return 0;
}

/* ---------------------------------------------------------------------------------------------
 * 3. Thelen 2003 musculotendon unit
 * ------------------------------------------------------------------------------------------- */

/* curve values at their knots */
static int test_hf_curve_knots(void) {
    HillFlvParams p = hill_flv_default_params();
    /* OpenSim 4 Thelen2003Muscle::constructProperties(): KshapeActive 0.45, KshapePassive 5,
     * FmaxMuscleStrain 0.6, Af 0.25, Flen 1.4, fv_linear_extrap_threshold 0.95, FmaxTendonStrain
     * 0.04; calcdlceN: (2 + 2/Af) and (0.25 + 0.75 a) */
    ENSURE(p.fl_gamma == 0.45 && p.fpe_kpe == 5.0 && p.fpe_e0 == 0.6);
    ENSURE(p.fv_af == 0.25 && p.fv_flen == 1.4 && p.max_contraction_velocity == 10.0);
    ENSURE(p.fv_ecc_slope_factor == 2.0 && p.fv_activation_scaling == 1 && p.fv_extrap_threshold == 0.95);
    ENSURE(p.tendon_strain_at_f0 == 0.04 && p.tendon_compliant == 0);
    ENSURE(p.tau_act == 0.015 && p.tau_deact == 0.050 && p.min_activation == 0.01);
    double g = sqrt(p.fl_gamma);
    ENSURE_NEAR(hill_flv_active_fl(&p, 1.0), 1.0, 1e-15);
    ENSURE_REL(hill_flv_active_fl(&p, 1.0 + g), exp(-1.0), 1e-12);
    ENSURE_REL(hill_flv_active_fl(&p, 1.0 - g), exp(-1.0), 1e-12);
    ENSURE(hill_flv_passive_fl(&p, 1.0) == 0.0);
    ENSURE(hill_flv_passive_fl(&p, 0.7) == 0.0);
    ENSURE_REL(hill_flv_passive_fl(&p, 1.0 + p.fpe_e0), 1.0, 1e-12);
    /* passive by hand at lm~ = 1.3 with OpenSim's kPE = 5: (e^{5*0.5} - 1)/(e^5 - 1) */
    ENSURE_REL(hill_flv_passive_fl(&p, 1.3), (exp(2.5) - 1.0) / (exp(5.0) - 1.0), 1e-12);
    ENSURE_NEAR(hill_flv_fv(&p, 0.0), 1.0, 1e-15);
    ENSURE_NEAR(hill_flv_fv(&p, -1.0), 0.0, 1e-15);
    /* OpenSim's linear tail beyond vmax: slope 1 + 1/Af = 5 at f = 0 */
    ENSURE_REL(hill_flv_fv(&p, -1.7), -0.7 / 5.0, 1e-12);
    /* without the eccentric tail (threshold 1) the hyperbola tends to Flen */
    HillFlvParams q = p;
    q.fv_extrap_threshold = 1.0;
    ENSURE(hill_flv_fv(&q, 1.0) < q.fv_flen && hill_flv_fv(&q, 1.0) > 1.0);
    ENSURE_NEAR(hill_flv_fv(&q, 1e7), q.fv_flen, 1e-6);
    /* monotone increasing over the whole range */
    double prev = hill_flv_fv(&p, -1.0);
    for (int i = 1; i <= 400; i++) {
        double f = hill_flv_fv(&p, -1.0 + 0.01 * i);
        ENSURE(f > prev);
        prev = f;
    }
    return 0;
}

/* fV is continuous at v = 0; with c = 1 so is its slope; Thelen's own branch (c = 2, the default
 * as OpenSim) has twice the shortening slope */
static int test_hf_fv_continuity(void) {
    HillFlvParams p = hill_flv_default_params();
    p.fv_ecc_slope_factor = 1.0;
    const double h = 1e-6;
    ENSURE_NEAR(hill_flv_fv(&p, -1e-12), hill_flv_fv(&p, 1e-12), 1e-10);
    double left = (hill_flv_fv(&p, 0.0) - hill_flv_fv(&p, -h)) / h;
    double right = (hill_flv_fv(&p, h) - hill_flv_fv(&p, 0.0)) / h;
    double hill_slope = 1.0 + 1.0 / p.fv_af; /* d/dv~ of (1 + v~)/(1 - v~/Af) at 0 */
    ENSURE_REL(left, hill_slope, 1e-4);
    ENSURE_REL(right, hill_slope, 1e-4);
    ENSURE_REL(right, left, 1e-4);
    /* Thelen 2003 eq. 7 exactly: (2 + 2/Af) -> slope ratio 2, still continuous */
    p.fv_ecc_slope_factor = 2.0;
    ENSURE_NEAR(hill_flv_fv(&p, 1e-12), 1.0, 1e-10);
    double right2 = (hill_flv_fv(&p, h) - hill_flv_fv(&p, 0.0)) / h;
    ENSURE_REL(right2, 2.0 * hill_slope, 1e-4);
    /* Thelen eq. 6-7 eccentric, solved for v~: v~ = (f - 1)(Flen - 1)/((2 + 2/Af)(Flen - f)),
     * below the linear tail (f < 0.95 Flen, v~ < 0.189) */
    double f = hill_flv_fv(&p, 0.15);
    double v = (f - 1.0) * (p.fv_flen - 1.0) / ((2.0 + 2.0 / p.fv_af) * (p.fv_flen - f));
    ENSURE_REL(v, 0.15, 1e-12);
    return 0;
}

/* Hill's hyperbola (v + b)(F + a) = b (F0 + a) at many shortening speeds, also through the
 * rigid-tendon pipeline (a = 1, lm = lopt, no pennation: F_T = F0 fV) */
static int test_hf_hill_hyperbola(void) {
    HillFlvParams p = hill_flv_default_params();
    p.max_isometric_force = 800.0;
    p.optimal_fiber_length = 0.12;
    p.tendon_slack_length = 0.25;
    double f0 = p.max_isometric_force;
    double vmax = p.max_contraction_velocity * p.optimal_fiber_length; /* m/s */
    double a = p.fv_af * f0, b = p.fv_af * vmax;
    for (int i = 0; i < 200; i++) {
        double v = vmax * i / 200.0; /* shortening speed, m/s */
        double force = f0 * hill_flv_fv(&p, -v / vmax);
        ENSURE_REL((v + b) * (force + a), b * (f0 + a), 1e-9);
        HillFlvResult r = hill_flv_rigid(&p, p.tendon_slack_length + p.optimal_fiber_length, -v, 1.0);
        ENSURE_REL(r.fiber_velocity, -v, 1e-12);
        ENSURE_REL((v + b) * (r.tendon_force + a), b * (f0 + a), 1e-9);
    }
    return 0;
}

/* rigid tendon with pennation: 3-4-5 and 5-12-13 triangles */
static int test_hf_rigid_pennation(void) {
    HillFlvParams p = hill_flv_default_params();
    p.max_isometric_force = 500.0;
    p.optimal_fiber_length = 0.10;
    p.tendon_slack_length = 0.20;
    p.pennation_angle = asin(0.6); /* h = 0.06 m */
    /* along-tendon 0.08 m, height 0.06 m -> fibre 0.10 m, cos alpha 0.8 */
    HillFlvResult r = hill_flv_rigid(&p, 0.28, 0.5, 0.7);
    ENSURE_REL(r.fiber_length, 0.10, 1e-12);
    ENSURE_REL(r.cos_alpha, 0.8, 1e-12);
    ENSURE_REL(r.fiber_velocity, 0.4, 1e-12);
    /* vmax scaled by (0.25 + 0.75 a) = 0.775 at a = 0.7 */
    ENSURE_REL(r.fiber_velocity_norm, 0.4 / (0.775 * 10.0 * 0.10), 1e-12);
    ENSURE_REL(r.tendon_length, 0.20, 1e-12);
    ENSURE(!r.fiber_at_min);
    double fv = hill_flv_fv(&p, 0.4 / 0.775);
    ENSURE_REL(r.fl, 1.0, 1e-12);
    ENSURE(r.fpe == 0.0);
    ENSURE_REL(r.fv, fv, 1e-12);
    ENSURE_REL(r.tendon_force, 500.0 * 0.7 * fv * 0.8, 1e-12);
    /* h = 0.05 m (alpha0 = 30 deg), along 0.12 m -> fibre 0.13 m, cos alpha 12/13, stretched */
    p.pennation_angle = asin(0.5);
    r = hill_flv_rigid(&p, 0.32, -0.26, 1.0);
    ENSURE_REL(r.fiber_length, 0.13, 1e-12);
    ENSURE_REL(r.cos_alpha, 12.0 / 13.0, 1e-12);
    ENSURE_REL(r.fiber_velocity, -0.24, 1e-12);
    double fl = exp(-(0.3 * 0.3) / 0.45), fpe = (exp(5.0 * 0.3 / 0.6) - 1.0) / (exp(5.0) - 1.0);
    double fv2 = (1.0 - 0.24) / (1.0 + 0.24 / 0.25);
    ENSURE_REL(r.tendon_force, 500.0 * (fl * fv2 + fpe) * 12.0 / 13.0, 1e-12);
    ENSURE_REL(r.passive_force, 500.0 * fpe, 1e-12);
    /* activation is clamped to [min, 1] */
    r = hill_flv_rigid(&p, 0.32, 0.0, 0.0);
    ENSURE(r.activation == p.min_activation);
    /* an MTU shorter than the tendon holds the fibre at its minimum, with finite force */
    r = hill_flv_rigid(&p, 0.15, -1.0, 1.0);
    ENSURE(r.fiber_at_min);
    ENSURE_REL(r.fiber_length, hill_flv_min_fiber_length(&p), 1e-12);
    /* the shortest fibre is h / sin(max_pennation): OpenSim's acos(0.1) by default, settable */
    ENSURE_REL(hill_flv_min_fiber_length(&p), 0.05 / sqrt(1.0 - 0.01), 1e-12);
    HillFlvParams q = p;
    q.max_pennation = asin(0.5); /* 30 deg: lmin = 0.05 / 0.5 */
    ENSURE_REL(hill_flv_min_fiber_length(&q), 0.10, 1e-12);
    ENSURE(isfinite(r.tendon_force) && r.tendon_force >= 0.0);
    return 0;
}

/* a rigid tendon shorter than its slack length is slack: it transmits no force, whatever the
 * fibre's parameters and activation; just taut (fibre at optimal length) it transmits the
 * fibre's force a F0 fL(1) fV(0) cos(alpha) */
static int test_hf_rigid_slack_tendon(void) {
    HillFlvParams p = hill_flv_default_params();
    const double f0s[] = {1000.0, 250.0}, lopts[] = {0.1, 0.05}, pens[] = {0.0, 0.3};
    for (int c = 0; c < 2; c++) {
        p.max_isometric_force = f0s[c];
        p.optimal_fiber_length = lopts[c];
        p.pennation_angle = pens[c];
        for (double lmtu = 0.05; lmtu < p.tendon_slack_length; lmtu += 0.01) {
            for (double a = 0.0; a <= 1.0; a += 0.25) {
                HillFlvResult r = hill_flv_rigid(&p, lmtu, -0.1, a);
                ENSURE(r.tendon_force == 0.0);
                ENSURE(r.fiber_force == 0.0 && r.active_force == 0.0 && r.passive_force == 0.0);
                ENSURE(r.tendon_slack);
            }
        }
        /* just taut at the optimal fibre length */
        double h = p.optimal_fiber_length * sin(p.pennation_angle);
        double along = sqrt(p.optimal_fiber_length * p.optimal_fiber_length - h * h);
        HillFlvResult r = hill_flv_rigid(&p, p.tendon_slack_length + along, 0.0, 0.8);
        ENSURE(!r.tendon_slack);
        ENSURE_REL(r.tendon_force, 0.8 * p.max_isometric_force * cos(p.pennation_angle), 1e-12);
    }
    return 0;
}

/* Thelen tendon curve: toe to 0.33 F0 at ~0.609 e0, linear slope ~1.712/e0, 1 at e0, C1 */
static int test_hf_tendon_curve(void) {
    HillFlvParams p = hill_flv_default_params();
    double e0 = p.tendon_strain_at_f0;
    double e3 = exp(3.0), etoe = 99.0 * e0 * e3 / (166.0 * e3 - 67.0);
    ENSURE(hill_flv_tendon_fl(&p, 0.0) == 0.0);
    ENSURE(hill_flv_tendon_fl(&p, -0.01) == 0.0);
    ENSURE_REL(hill_flv_tendon_fl(&p, e0), 1.0, 1e-12);
    ENSURE_REL(hill_flv_tendon_fl(&p, etoe), 0.33, 1e-12);
    ENSURE_REL(etoe / e0, 0.609, 1e-3);
    const double h = 1e-9;
    double below = (hill_flv_tendon_fl(&p, etoe) - hill_flv_tendon_fl(&p, etoe - h)) / h;
    double above = (hill_flv_tendon_fl(&p, etoe + h) - hill_flv_tendon_fl(&p, etoe)) / h;
    ENSURE_REL(below, above, 1e-4);
    ENSURE_REL(above * e0, 1.712, 1e-3);
    return 0;
}

/* da/dt by the formula, and time to 63 % against the closed-form solution of the ODE and an
 * independent fine RK4 integration */
static double act_rate_ref(double a, double u, double ta, double td) {
    double tau = u > a ? ta * (0.5 + 1.5 * a) : td / (0.5 + 1.5 * a);
    return (u - a) / tau;
}
static double act_rk4_time_to(double a0, double u, double ta, double td, double target) {
    const double h = 1e-6;
    double a = a0, t = 0.0;
    for (int i = 0; i < 2000000; i++) {
        double k1 = act_rate_ref(a, u, ta, td);
        double k2 = act_rate_ref(a + 0.5 * h * k1, u, ta, td);
        double k3 = act_rate_ref(a + 0.5 * h * k2, u, ta, td);
        double k4 = act_rate_ref(a + h * k3, u, ta, td);
        double an = a + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
        if ((a - target) * (an - target) <= 0.0) return t + h * (target - a) / (an - a);
        a = an;
        t += h;
    }
    return -1.0;
}
static int test_hf_activation_time_constants(void) {
    HillFlvParams p = hill_flv_default_params();
    const double ta = p.tau_act, td = p.tau_deact, m = p.min_activation, dt = 0.001;
    enum { N = 400 };
    static double a[N + 1];
    /* rate at the start of a step 0 -> 1 from a = 0.01 */
    ENSURE_REL(hill_flv_activation_rate(&p, m, 1.0), (1.0 - m) / (ta * (0.5 + 1.5 * m)), 1e-12);
    ENSURE_REL(hill_flv_activation_rate(&p, 1.0, 0.0), (m - 1.0) / (td / 2.0), 1e-12);
    ENSURE(hill_flv_activation_rate(&p, 0.3, 0.3) == 0.0);
    /* activation: u = 1 from a0 = amin; t(a) = ta [-1.5 (a - a0) + 2 ln((1 - a0)/(1 - a))] */
    double a0 = m, target = a0 + (1.0 - exp(-1.0)) * (1.0 - a0);
    double t_exact = ta * (-1.5 * (target - a0) + 2.0 * log((1.0 - a0) / (1.0 - target)));
    double t_rk4 = act_rk4_time_to(a0, 1.0, ta, td, target);
    ENSURE_NEAR(t_rk4, t_exact, 1e-7);
    a[0] = a0;
    for (int i = 1; i <= N; i++) a[i] = hill_flv_activation_step(&p, a[i - 1], 1.0, dt);
    double t_step = crossing_time(a, N + 1, dt, target);
    ENSURE_NEAR(t_step, t_exact, 1e-4);
    /* deactivation: u = 0 (clamped to amin) from a0 = 1;
     * t(a) = td A [ln((a0 - m)/(c + 1.5 a0)) - ln((a - m)/(c + 1.5 a))], A = 1/(c + 1.5 m), c = 0.5 */
    a0 = 1.0;
    target = m + exp(-1.0) * (a0 - m);
    double A = 1.0 / (0.5 + 1.5 * m);
    t_exact = td * A * (log((a0 - m) / (0.5 + 1.5 * a0)) - log((target - m) / (0.5 + 1.5 * target)));
    t_rk4 = act_rk4_time_to(a0, m, ta, td, target);
    ENSURE_NEAR(t_rk4, t_exact, 1e-7);
    a[0] = a0;
    for (int i = 1; i <= N; i++) a[i] = hill_flv_activation_step(&p, a[i - 1], 0.0, dt);
    t_step = crossing_time(a, N + 1, dt, target);
    ENSURE_NEAR(t_step, t_exact, 1e-4);
    /* deactivation is slower than activation, as the time constants say */
    ENSURE(t_exact > 0.03);
    return 0;
}

/* activation never leaves [amin, 1] and never overshoots the excitation, whatever dt */
static int test_hf_activation_bounds(void) {
    HillFlvParams p = hill_flv_default_params();
    const double dts[4] = {1e-4, 1e-3, 0.05, 1.0};
    const double us[7] = {-1.0, 0.0, 0.3, 1.0, 2.0, 0.005, 0.7};
    for (int k = 0; k < 4; k++) {
        double a = 0.5;
        for (int i = 0; i < 700; i++) {
            double u = us[(i / 100 + k) % 7];
            double uc = u < p.min_activation ? p.min_activation : (u > 1.0 ? 1.0 : u);
            double an = hill_flv_activation_step(&p, a, u, dts[k]);
            ENSURE(an >= p.min_activation && an <= 1.0);
            if (uc >= a) ENSURE(an >= a && an <= uc);
            if (uc <= a) ENSURE(an <= a && an >= uc);
            a = an;
        }
    }
    /* out-of-range input activation is clamped */
    ENSURE(hill_flv_activation_step(&p, -0.5, 0.0, 0.0) == p.min_activation);
    ENSURE(hill_flv_activation_step(&p, 1.5, 1.0, 0.001) == 1.0);
    return 0;
}

/* arm26 BIClong / TRIlong (Thelen2003Muscle rows of elbow-muscles.csv) */
static HillFlvParams arm26_muscle(int tri) {
    HillFlvParams p = hill_flv_default_params();
    if (tri) {
        p.max_isometric_force = 798.52;
        p.optimal_fiber_length = 0.134;
        p.tendon_slack_length = 0.143;
        p.pennation_angle = 0.20943951;
    } else {
        p.max_isometric_force = 624.3;
        p.optimal_fiber_length = 0.1157;
        p.tendon_slack_length = 0.2723;
        p.pennation_angle = 0.0;
    }
    return p;
}

/* compliant tendon: static equilibrium balances fibre and tendon force; a very stiff tendon
 * reproduces the rigid tendon */
static int test_hf_compliant_equilibrium(void) {
    for (int tri = 0; tri < 2; tri++) {
        HillFlvParams p = arm26_muscle(tri);
        const double acts[3] = {0.01, 0.5, 1.0};
        const double stretch[3] = {0.9, 1.0, 1.15};
        for (int ia = 0; ia < 3; ia++) {
            for (int is = 0; is < 3; is++) {
                double lmtu = p.tendon_slack_length * 1.01 + stretch[is] * p.optimal_fiber_length;
                double lm = hill_flv_compliant_equilibrium(&p, lmtu, acts[ia]);
                HillFlvResult r = hill_flv_compliant_eval(&p, lm, 0.0, lmtu, acts[ia]);
                ENSURE(!r.fiber_at_min);
                ENSURE(r.tendon_strain > 0.0 && r.tendon_strain < 0.1);
                ENSURE_NEAR(r.fiber_force * r.cos_alpha, r.tendon_force, 1e-9 * p.max_isometric_force);
                /* geometry closes: fibre along the tendon + tendon = MTU */
                ENSURE_NEAR(lm * r.cos_alpha + r.tendon_length, lmtu, 1e-12);
            }
        }
        /* stiff tendon limit */
        p.tendon_strain_at_f0 = 1e-7;
        double lmtu = p.tendon_slack_length + 1.05 * p.optimal_fiber_length;
        HillFlvResult rigid = hill_flv_rigid(&p, lmtu, 0.0, 0.6);
        double lm = hill_flv_compliant_equilibrium(&p, lmtu, 0.6);
        HillFlvResult comp = hill_flv_compliant_eval(&p, lm, 0.0, lmtu, 0.6);
        ENSURE_REL(lm, rigid.fiber_length, 1e-5);
        ENSURE_REL(comp.tendon_force, rigid.tendon_force, 1e-4);
    }
    return 0;
}

/* backward Euler at 1 ms: monotone convergence to the equilibrium even at minimum activation,
 * where the fibre-tendon time constant is far below 1 ms */
static int test_hf_compliant_step_converges(void) {
    const double acts[2] = {0.01, 1.0};
    for (int tri = 0; tri < 2; tri++) {
        HillFlvParams p = arm26_muscle(tri);
        for (int ia = 0; ia < 2; ia++) {
            double lmtu = p.tendon_slack_length * 1.01 + p.optimal_fiber_length;
            double leq = hill_flv_compliant_equilibrium(&p, lmtu, acts[ia]);
            double lm = 0.95 * leq, err_prev = fabs(lm - leq);
            for (int i = 0; i < 2000; i++) {
                HillFlvResult r = hill_flv_compliant_step(&p, lm, lmtu, acts[ia], 0.001);
                /* force balance holds at every step */
                ENSURE_NEAR(r.fiber_force * r.cos_alpha, r.tendon_force, 1e-9 * p.max_isometric_force);
                ENSURE_NEAR(r.fiber_velocity, (r.fiber_length - lm) / 0.001, 1e-9);
                double err = fabs(r.fiber_length - leq);
                ENSURE(err <= err_prev + 1e-15);
                ENSURE(r.fiber_length <= leq + 1e-12); /* no overshoot */
                err_prev = err;
                lm = r.fiber_length;
            }
            ENSURE_REL(lm, leq, 1e-9);
        }
    }
    return 0;
}

/* a stiff compliant tendon follows the rigid one during a constant-speed shortening ramp */
static int test_hf_compliant_matches_rigid_ramp(void) {
    HillFlvParams p = arm26_muscle(1);
    p.tendon_strain_at_f0 = 1e-6;
    const double dt = 0.001, vmtu = -0.1;
    double l0 = p.tendon_slack_length + 1.1 * p.optimal_fiber_length;
    double lm = hill_flv_compliant_equilibrium(&p, l0, 1.0);
    for (int i = 1; i <= 200; i++) {
        double lmtu = l0 + vmtu * dt * i;
        HillFlvResult c = hill_flv_compliant_step(&p, lm, lmtu, 1.0, dt);
        HillFlvResult r = hill_flv_rigid(&p, lmtu, vmtu, 1.0);
        lm = c.fiber_length;
        if (i > 5) {
            ENSURE_REL(c.fiber_velocity, r.fiber_velocity, 2e-2);
            ENSURE_REL(c.tendon_force, r.tendon_force, 2e-2);
        }
    }
    return 0;
}

/* ---------------------------------------------------------------------------------------------
 * 3b. Thelen 2003 as OpenSim computes it (issue 13): the expected values come from the published
 * formulas written out here, not from law_hill_flv.c.
 * ------------------------------------------------------------------------------------------- */

/* OpenSim 4 Thelen2003Muscle::calcdlceN (Thelen 2003 eqs. 6-7 with OpenSim's linear
 * extrapolation), written out: the normalised fibre velocity dlce/(vmax lopt) at which a fibre
 * of activation a and active force-length fal develops a fal f. Constants: Af 0.25, Flen 1.4,
 * fv_linear_extrap_threshold 0.95. */
static double ref_opensim_dlceN(double a, double fal, double f) {
    const double af = 0.25, flen = 1.4, thr = 0.95;
    double afl = a * fal, Fm = afl * f, asyE = afl * flen, b, db;
    if (Fm > 0.0 && Fm < asyE * thr) {
        b = Fm <= afl ? afl + Fm / af : ((2.0 + 2.0 / af) * (afl * flen - Fm)) / (flen - 1.0);
        return (0.25 + 0.75 * a) * (Fm - afl) / b;
    }
    double Fm0 = Fm <= 0.0 ? 0.0 : thr * asyE;
    if (Fm <= 0.0) {
        b = afl + Fm0 / af;
        db = 1.0 / af;
    } else {
        b = ((2.0 + 2.0 / af) * (afl * flen - Fm0)) / (flen - 1.0);
        db = ((2.0 + 2.0 / af) * (-1.0)) / (flen - 1.0);
    }
    double dlce0 = (0.25 + 0.75 * a) * (Fm0 - afl) / b;
    double dlcedFm = (0.25 + 0.75 * a) / b - ((0.25 + 0.75 * a) * (Fm0 - afl) / (b * b)) * db;
    return dlce0 + dlcedFm * (Fm - Fm0);
}

/* the check: a = 0.25, fibre shortening at 1 lopt/s, vmax 10 lopt/s -> fV 0.403 as
 * OpenSim (0.643 without the (0.25 + 0.75 a) scaling); and over activations and speeds our
 * forward fV is OpenSim's inverse: calcdlceN(a, fal, a fal fV(v)) = v */
static int test_hf_opensim_force_velocity(void) {
    HillFlvParams p = hill_flv_default_params();
    p.max_isometric_force = 1000.0;
    p.optimal_fiber_length = 0.1;
    p.tendon_slack_length = 0.2;
    const double lopt = p.optimal_fiber_length, vmax = p.max_contraction_velocity;
    /* rigid tendon, no pennation, fibre at lopt: the fibre velocity is the MTU's */
    HillFlvResult r = hill_flv_rigid(&p, 0.3, -1.0 * lopt, 0.25);
    ENSURE_NEAR(r.fv, 0.403, 5e-4);
    ENSURE_NEAR(ref_opensim_dlceN(0.25, 1.0, r.fv), -1.0 / vmax, 1e-12);
    ENSURE_NEAR(r.tendon_force, 1000.0 * 0.25 * r.fv, 1e-9);
    /* without the scaling the same point gives Hill's 0.643 (the old default) */
    HillFlvParams q = p;
    q.fv_activation_scaling = 0;
    ENSURE_NEAR(hill_flv_rigid(&q, 0.3, -1.0 * lopt, 0.25).fv, 0.643, 5e-4);
    const double acts[] = {0.01, 0.1, 0.25, 0.6, 1.0};
    for (int ia = 0; ia < 5; ia++) {
        for (int i = -150; i <= 150; i++) {
            double vN = 0.01 * i; /* dlce/(vmax lopt), shortening < 0, both linear tails included */
            HillFlvResult s = hill_flv_rigid(&p, 0.3, vN * vmax * lopt, acts[ia]);
            ENSURE_NEAR(ref_opensim_dlceN(acts[ia], 1.0, s.fv), vN, 1e-9);
        }
    }
    /* also off the optimal length (fal < 1): the inverse does not depend on fal */
    HillFlvResult s = hill_flv_rigid(&p, 0.2 + 1.2 * lopt, 0.3 * vmax * lopt, 0.5);
    ENSURE(s.fl < 0.95);
    ENSURE_NEAR(ref_opensim_dlceN(0.5, s.fl, s.fv), 0.3, 1e-9);
    /* eccentric slope at v = 0+ is (2 + 2/Af) / ... : OpenSim's b at f = 1 gives
     * df/dvN = (2 + 2/Af) / ((0.25 + 0.75 a)(Flen - 1)) x (Flen - 1) = 10 / (0.25 + 0.75 a) */
    const double h = 1e-7;
    double slope = (hill_flv_rigid(&p, 0.3, h * vmax * lopt, 1.0).fv - 1.0) / h;
    ENSURE_REL(slope, (2.0 + 2.0 / 0.25), 1e-5);
    return 0;
}

/* Thelen / OpenSim calcfse written out: toe exp(3 x/etoe) up to 0.33, then linear */
static double ref_thelen_fse(double strain, double e0) {
    double e3 = exp(3.0), etoe = 99.0 * e0 * e3 / (166.0 * e3 - 67.0);
    double klin = 0.67 / (e0 - etoe);
    if (strain > etoe) return klin * (strain - etoe) + 0.33;
    if (strain > 0.0) return 0.33 / (e3 - 1.0) * (exp(3.0 * strain / etoe) - 1.0);
    return 0.0;
}
/* Thelen fibre force along the tendon F0 (a fL fV + fPE) cos(alpha), fibre at rest (fV = 1),
 * OpenSim default shapes (gamma 0.45, kPE 5, e0 0.6), constant-thickness pennation */
static double ref_thelen_fiber_force_along(const HillFlvParams *p, double lm, double a) {
    double ln = lm / p->optimal_fiber_length;
    double fl = exp(-(ln - 1.0) * (ln - 1.0) / 0.45);
    double fpe = ln > 1.0 ? (exp(5.0 * (ln - 1.0) / 0.6) - 1.0) / (exp(5.0) - 1.0) : 0.0;
    double h = p->optimal_fiber_length * sin(p->pennation_angle);
    return p->max_isometric_force * (a * fl + fpe) * sqrt(1.0 - (h / lm) * (h / lm));
}

/* compliant tendon through the law's class (what the simulator calls) at 1 ms: isometric, the
 * state settles where tendon force = F0 fse(strain) = fibre force x cos(pennation) (formulas
 * above); with a small tendon strain it agrees with the rigid tendon, with a long compliant
 * tendon it does not (so the comparison can fail) */
static int test_hf_compliant_law_isometric(void) {
    const MuscleLawClass *cls = muscle_law_class(MUSCLE_HILL_FLV);
    ENSURE(cls);
    const double dt = 0.001;
    for (int tri = 0; tri < 2; tri++) {
        HillFlvParams p = arm26_muscle(tri);
        p.tendon_compliant = 1;
        const double stretch[2] = {1.0, 1.15};
        for (int is = 0; is < 2; is++) {
            double lmtu = p.tendon_slack_length * 1.02 + stretch[is] * p.optimal_fiber_length;
            HillFlvLawState st;
            MuscleLawOutput out;
            cls->init(&p, lmtu, 0.0, &st);
            double T = 0.0;
            for (int k = 0; k < 3000; k++) T = cls->step(&p, &st, lmtu, 0.0, 0.6, dt, &out);
            double lm = st.fiber_length;
            double h = p.optimal_fiber_length * sin(p.pennation_angle);
            double cosa = sqrt(1.0 - (h / lm) * (h / lm));
            double strain = (lmtu - lm * cosa - p.tendon_slack_length) / p.tendon_slack_length;
            ENSURE(strain > 0.0 && strain < 0.05);
            ENSURE_REL(T, p.max_isometric_force * ref_thelen_fse(strain, p.tendon_strain_at_f0), 1e-9);
            ENSURE_REL(T, ref_thelen_fiber_force_along(&p, lm, st.activation), 1e-6);
            ENSURE_NEAR(st.activation, 0.6, 1e-9);
        }
    }
    /* small tendon strain: stiff tendon (strain at F0 0.2 %) -> compliant = rigid within 1 % */
    HillFlvParams p = arm26_muscle(0);
    double lmtu = p.tendon_slack_length + 0.75 * p.optimal_fiber_length;
    HillFlvParams rig = p, comp = p;
    comp.tendon_compliant = 1;
    comp.tendon_strain_at_f0 = 0.002;
    HillFlvLawState sr, sc;
    MuscleLawOutput out;
    cls->init(&rig, lmtu, 0.0, &sr);
    cls->init(&comp, lmtu, 0.0, &sc);
    double Tr = 0, Tc = 0;
    for (int k = 0; k < 3000; k++) {
        Tr = cls->step(&rig, &sr, lmtu, 0.0, 0.8, dt, &out);
        Tc = cls->step(&comp, &sc, lmtu, 0.0, 0.8, dt, &out);
    }
    double strain = (lmtu - sc.fiber_length - comp.tendon_slack_length) / comp.tendon_slack_length;
    ENSURE(strain < 0.002);
    ENSURE_REL(Tc, Tr, 1e-2);
    /* OpenSim's default tendon (4 % at F0) on this long tendon (0.27 m), fibres on the ascending limb
     * (rigid 0.75 lopt): 9 % less force, a different answer */
    comp.tendon_strain_at_f0 = 0.04;
    cls->init(&comp, lmtu, 0.0, &sc);
    for (int k = 0; k < 3000; k++) Tc = cls->step(&comp, &sc, lmtu, 0.0, 0.8, dt, &out);
    ENSURE(fabs(Tc - Tr) > 0.05 * Tr);
    return 0;
}

/* stable at the simulator's 1 ms step: a 2 Hz, +-1 cm MTU stretch with excitation switching
 * between 0 and 1 every 0.25 s: finite, force balance at every step, force within [0, 1.8 F0] */
static int test_hf_compliant_law_stable(void) {
    const MuscleLawClass *cls = muscle_law_class(MUSCLE_HILL_FLV);
    const double dt = 0.001;
    for (int tri = 0; tri < 2; tri++) {
        HillFlvParams p = arm26_muscle(tri);
        p.tendon_compliant = 1;
        double l0 = p.tendon_slack_length * 1.02 + p.optimal_fiber_length;
        HillFlvLawState st;
        MuscleLawOutput out;
        cls->init(&p, l0, 0.0, &st);
        for (int k = 1; k <= 4000; k++) {
            double tt = k * dt;
            double lmtu = l0 + 0.01 * sin(2.0 * M_PI * 2.0 * tt);
            double vmtu = 0.01 * 2.0 * M_PI * 2.0 * cos(2.0 * M_PI * 2.0 * tt);
            double u = ((int)(tt / 0.25)) % 2 ? 1.0 : 0.0;
            double T = cls->step(&p, &st, lmtu, vmtu, u, dt, &out);
            ENSURE(isfinite(T) && isfinite(st.fiber_length));
            ENSURE(T >= 0.0 && T <= 1.8 * p.max_isometric_force);
            double h = p.optimal_fiber_length * sin(p.pennation_angle);
            double cosa = sqrt(1.0 - (h / st.fiber_length) * (h / st.fiber_length));
            double strain = (lmtu - st.fiber_length * cosa - p.tendon_slack_length) / p.tendon_slack_length;
            ENSURE_NEAR(T, p.max_isometric_force * ref_thelen_fse(strain, p.tendon_strain_at_f0),
                        1e-9 * p.max_isometric_force);
        }
    }
    return 0;
}

TEST_MAIN(test_lh_defaults, test_lh_isometric_steady_state, test_lh_time_constant, test_lh_output_clamp,
          test_lh_length_tension, test_lh_stimulus_tension, test_lh_rate_and_velocity,
          test_lh_end_to_end_neuron, test_lh_stability_bound, test_neuron_steady_state, test_neuron_time_constant,
          test_neuron_dt_independence, test_neuron_precomputed_decay, test_hf_curve_knots, test_hf_fv_continuity, test_hf_hill_hyperbola,
          test_hf_rigid_pennation, test_hf_rigid_slack_tendon, test_hf_tendon_curve, test_hf_activation_time_constants,
          test_hf_activation_bounds, test_hf_compliant_equilibrium, test_hf_compliant_step_converges,
          test_hf_compliant_matches_rigid_ramp, test_hf_opensim_force_velocity, test_hf_compliant_law_isometric,
          test_hf_compliant_law_stable)
