/* The paper's section VI, honestly: every criterion of paper.c (the paper's statement turned
 * into a range, never a window around this model's output) for both geometries.
 *
 * A criterion not in `expected_deviations` must agree; one in it must deviate. So the test
 * fails loudly both when an agreeing criterion starts to deviate (a regression) and when a
 * listed deviation starts to agree (then remove it from the list, and regenerate the README
 * table: `elbowsim paper-report --markdown`). Each listed deviation says why it deviates; the
 * README's results section says the same. The trajectories themselves are pinned bit for bit
 * by the golden hashes (tests/test_golden.sh), so no snapshot windows are kept here. */
#include <stdlib.h>
#include <string.h>

#include "model.h"
#include "paper.h"
#include "run.h"
#include "sim.h"
#include "test.h"
#include "vec3.h"

typedef struct {
    PaperGeometry geometry;
    PaperCriterionId criterion;
    const char *why;
} ExpectedDeviation;

static const ExpectedDeviation expected_deviations[] = {
    {PAPER_GEOMETRY_ANATOMICAL, PAPER_BICEPS_SHORTENING,
     "anatomical biceps moment arm 3.8 cm at 90 deg (paper's implied 2.3 cm)"},
    {PAPER_GEOMETRY_ANATOMICAL, PAPER_TRICEPS_RATIO, "anatomical triceps arm (1.9 cm) is half the biceps' (3.8 cm)"},
    {PAPER_GEOMETRY_ANATOMICAL, PAPER_ELEVATION_AT_5S, "anatomical arms: equilibrium at 36 deg"},
    {PAPER_GEOMETRY_ANATOMICAL, PAPER_OVERSHOOT,
     "a 1.67 kg forearm on the paper's muscles is underdamped: it overshoots and swings back"},
    {PAPER_GEOMETRY_PAPER, PAPER_OVERSHOOT,
     "a 1.67 kg forearm on the paper's muscles is underdamped: it rises onto the 145 deg stop"},
    {PAPER_GEOMETRY_ANATOMICAL, PAPER_BICEPS_TRICEPS_LENGTH,
     "the anatomical biceps tendon winds round the radius: it is the main supinator"},
    {PAPER_GEOMETRY_ANATOMICAL, PAPER_PRONATION_RETURN,
     "the passive return relaxes with B/Kpe = 0.6 s: from 53 deg, 1 deg takes ~2 s"},
    {PAPER_GEOMETRY_PAPER, PAPER_PRONATION_RETURN,
     "the passive return relaxes with B/Kpe = 0.6 s: from 58 deg, 1 deg takes ~2.5 s"},
};
#define NEXPECTED (int)(sizeof expected_deviations / sizeof expected_deviations[0])

static PaperReport g_report;
static int g_have = 0;

static int report(void) {
    if (g_have) return 0;
    ElbowError err = {0, ""};
    int rc = paper_report_run("scenes", &g_report, &err);
    if (rc) fprintf(stderr, "paper_report_run: %s\n", err.msg);
    g_have = rc == 0;
    return rc;
}

static const ExpectedDeviation *expected(int g, int c) {
    for (int k = 0; k < NEXPECTED; k++)
        if ((int)expected_deviations[k].geometry == g && (int)expected_deviations[k].criterion == c)
            return &expected_deviations[k];
    return NULL;
}

static int test_criteria_agree_or_are_listed(void) {
    ENSURE(report() == 0);
    int bad = 0, agree = 0;
    for (int g = 0; g < PAPER_GEOMETRY_COUNT; g++)
        for (int c = 0; c < PAPER_NCRITERIA; c++) {
            const PaperCriterion *pc = &paper_criteria[c];
            double v = g_report.geometry[g].value[c];
            int ok = g_report.geometry[g].agrees[c];
            const ExpectedDeviation *e = expected(g, c);
            agree += ok;
            if (e && ok) {
                bad++;
                printf("  FAIL  %-10s %-24s %.3f now AGREES with the paper [%g, %g]: remove it from "
                       "expected_deviations in tests/test_paper.c and regenerate the README table "
                       "(elbowsim paper-report --markdown)\n",
                       paper_geometry_names[g], pc->id, v, pc->lo, pc->hi);
            } else if (!e && !ok) {
                bad++;
                printf("  FAIL  %-10s %-24s %.3f DEVIATES from the paper [%g, %g] and is not an expected "
                       "deviation (a regression, or add it to the list with the reason)\n",
                       paper_geometry_names[g], pc->id, v, pc->lo, pc->hi);
            } else {
                printf("  %-8s %-10s %-24s %9.3f  paper [%g, %g]%s%s%s\n", ok ? "agrees" : "deviates",
                       paper_geometry_names[g], pc->id, v, pc->lo, pc->hi, e ? "  (expected: " : "",
                       e ? e->why : "", e ? ")" : "");
            }
        }
    printf("  %d of %d criteria agree (%d expected deviations)\n", agree, PAPER_GEOMETRY_COUNT * PAPER_NCRITERIA,
           NEXPECTED);
    ENSURE(bad == 0);
    return 0;
}

/* The paper geometry is what scenes/paper_geometry/arm.yaml says: biceps and triceps moment
 * arms 2.3 cm at 90 deg flexion, equal (within 0.5 mm) */
static int test_paper_geometry_moment_arms(void) {
    ElbowModel *m = calloc(1, sizeof *m);
    ENSURE(m);
    ElbowError err = {0, ""};
    ENSURE(run_load_model("scenes/paper_geometry/arm.yaml", NULL, 0, m, &err) == 0);
    /* flexion from its lower limit (0) in 90-deg steps: row 1 is 90 deg */
    double q[4], *arms = calloc(4 * (size_t)m->nmuscles, sizeof *arms);
    ENSURE(arms);
    long rows = run_moment_arms(m, 0, 90.0, q, arms, 4, &err);
    ENSURE(rows >= 2);
    ENSURE_NEAR(q[1], DEG2RAD(90), 1e-12);
    int br = model_find_muscle(m, "biceps_radius"), bu = model_find_muscle(m, "biceps_ulna"),
        tr = model_find_muscle(m, "triceps");
    ENSURE(br >= 0 && bu >= 0 && tr >= 0);
    double a_br = arms[m->nmuscles + br], a_bu = arms[m->nmuscles + bu], a_tr = arms[m->nmuscles + tr];
    printf("  moment arms at 90 deg: biceps_radius %.4f, biceps_ulna %.4f, triceps %.4f m\n", a_br, a_bu, a_tr);
    ENSURE_NEAR(a_br, 0.023, 0.0005);
    ENSURE_NEAR(a_bu, 0.023, 0.0005);
    ENSURE_NEAR(-a_tr, 0.023, 0.0005);
    free(arms);
    model_free(m);
    free(m);
    return 0;
}

/* The listed pronation-return deviation has the cause it names: after the impulse the passive
 * muscles relax as exp(-t Kpe / B) (the linear-Hill muscle with its tension near zero: Kpe x +
 * B dx/dt = 0), so the return's time constant is B / Kpe = 120 / 200 = 0.6 s, within 15 %,
 * in both geometries */
static int test_pronation_return_time_constant(void) {
    ENSURE(report() == 0);
    for (int g = 0; g < PAPER_GEOMETRY_COUNT; g++) {
        printf("  %s: return time constant %.3f s (B/Kpe = 0.6 s)\n", paper_geometry_names[g],
               g_report.geometry[g].pronation_decay_s);
        ENSURE_REL(g_report.geometry[g].pronation_decay_s, 120.0 / 200.0, 0.15);
        /* by the muscles (1 mm, 0.25 N): no forearm muscle has a pronation moment arm near
         * 5.7 cm, so 1 mm of length is more than 1 deg of pronation and the muscles are back
         * before the angle is (a finite time, within the run) */
        double muscles = g_report.geometry[g].pronation_muscles_back_s;
        printf("  %s: muscles back (1 mm, 0.25 N) %.3f s, angle within 1 deg %.3f s\n", paper_geometry_names[g],
               muscles, g_report.geometry[g].value[PAPER_PRONATION_RETURN]);
        ENSURE(isfinite(muscles) && muscles > 0);
        ENSURE(muscles < g_report.geometry[g].value[PAPER_PRONATION_RETURN]);
    }
    return 0;
}

/* flexion-lock moment [N m] after one settled step of the physio scene at 90 deg with posture
 * current I [nA] on the brachialis and no impulse: 0 when the posture balances the weight */
static double posture_imbalance(double I) {
    char cur[96];
    snprintf(cur, sizeof cur, "experiment.stimuli.brachialis_posture.amplitude_nA=%.9g", I);
    const char *sets[] = {"experiment.lock.flexion_deg=90", cur, "experiment.stimuli.biceps_radius_27nA.amplitude_nA=0",
                          "experiment.stimuli.biceps_ulna_27nA.amplitude_nA=0"};
    ElbowModel *m = calloc(1, sizeof *m);
    ElbowError err = {0, ""};
    double moment = NAN;
    if (m && run_load_model("scenes/biceps_impulse_physio.yaml", sets, 4, m, &err) == 0) {
        SimState *s = sim_create(m, &err);
        if (s && sim_step(s) == 0) moment = s->reactions.flexion_stop_moment;
        if (s) sim_destroy(s);
        model_free(m);
    }
    free(m);
    return moment;
}

/* the physio scene's postural current is the one that balances the forearm's weight at 90 deg
 * (bisection on the flexion lock's moment), within 0.1 nA: a change of paths or masses moves
 * it, and this test names the new value */
static int test_physio_posture_balances_weight(void) {
    ElbowModel *m = calloc(1, sizeof *m);
    ENSURE(m);
    ElbowError err = {0, ""};
    ENSURE(run_load_model("scenes/biceps_impulse_physio.yaml", NULL, 0, m, &err) == 0);
    double I_scene = NAN;
    for (int j = 0; j < m->nstimuli; j++)
        if (!strcmp(m->stimuli[j].name, "brachialis_posture")) I_scene = m->stimuli[j].amplitude;
    model_free(m);
    free(m);
    ENSURE(!isnan(I_scene));
    double lo = 0, hi = 100, mlo = posture_imbalance(lo), mhi = posture_imbalance(hi);
    ENSURE(!isnan(mlo) && !isnan(mhi) && (mlo > 0) != (mhi > 0));
    for (int k = 0; k < 30; k++) {
        double mid = 0.5 * (lo + hi), mm = posture_imbalance(mid);
        ENSURE(!isnan(mm));
        if ((mm > 0) == (mlo > 0)) lo = mid, mlo = mm;
        else hi = mid;
    }
    double I_bal = 0.5 * (lo + hi);
    printf("  posture current balancing the weight at 90 deg: %.3f nA; the scene's brachialis_posture: %.3f nA%s\n",
           I_bal, I_scene, fabs(I_bal - I_scene) > 0.1 ? "  <- set the scene to this value" : "");
    ENSURE_NEAR(I_scene, I_bal, 0.1);
    return 0;
}

/* the physio scene's posture is a stable equilibrium, not a neutral one: a 0.3 s biceps kick
 * (the 27 nA impulse cut off at 1.3 s, which lifts the forearm by about 0.6 deg) must die out,
 * the forearm back within 0.1 deg of its rest angle at 24 s. A force-controlled posture whose
 * moment does not fall as the forearm rises fails this: on the wrapped brachialis path with
 * its length-tension rest length at the 90 deg pose it drifts on to 101.2 deg. */
static int test_physio_posture_is_stable(void) {
    const char *sets[] = {"experiment.stimuli.biceps_radius_27nA.end=1.3", "experiment.stimuli.biceps_ulna_27nA.end=1.3"};
    ElbowModel *m = calloc(1, sizeof *m);
    ENSURE(m);
    ElbowError err = {0, ""};
    ENSURE(run_load_model("scenes/biceps_impulse_physio.yaml", sets, 2, m, &err) == 0);
    SimState *s = sim_create(m, &err);
    ENSURE(s);
    double q_rest = NAN, q_kick = 0;
    long n = (long)llround(m->experiment.duration / m->experiment.timestep);
    for (long k = 0; k < n; k++) {
        ENSURE(sim_step(s) == 0);
        double q = RAD2DEG(s->flexion);
        if (s->time <= 1.0 + 1e-9) q_rest = q;
        q_kick = fmax(q_kick, q);
    }
    double q_end = RAD2DEG(s->flexion);
    printf("  kick: rest %.3f deg, highest %.3f deg, at %.0f s %.3f deg\n", q_rest, q_kick, m->experiment.duration, q_end);
    ENSURE(q_kick - q_rest > 0.3); /* the kick moved it */
    ENSURE(fabs(q_end - q_rest) < 0.1);
    sim_destroy(s);
    model_free(m);
    free(m);
    return 0;
}

/* scenes/biceps_impulse_physio.yaml: the paper's impulse under gravity on the real forearm.
 * The paper's qualitative result in numbers (q = flexion; rise = q(6 s) - 90 deg):
 *   holds 90 deg at rest:  |q - 90| < 0.1 deg while only the postural current acts (0-1 s);
 *   rises:                 rise > 5 deg (the paper's figure shows a rise; its 50 deg is the
 *                          weightless arm's);
 *   without ringing:       q never falls while the impulse lasts (rate > -0.01 deg/s in 1-6 s), so
 *                          no overshoot: a second-order response overshoots by
 *                          exp(-pi z / sqrt(1 - z^2)), 0 only for damping ratio z >= 1;
 *   holds:                 q moves by less than 2 % of the rise over the impulse's last second;
 *   returns:               within 1 deg of 90 at the end, never more than 0.5 deg below 90 on the
 *                          way (no swing through), every tension back within 5 % (or 0.5 N) of its
 *                          value before the impulse. */
static int test_physio_impulse(void) {
    ElbowModel *m = calloc(1, sizeof *m);
    ENSURE(m);
    ElbowError err = {0, ""};
    ENSURE(run_load_model("scenes/biceps_impulse_physio.yaml", NULL, 0, m, &err) == 0);
    SimState *s = sim_create(m, &err);
    ENSURE(s);
    ENSURE(m->experiment.initial_settled && m->experiment.gravity[1] < -9);
    double *T1 = calloc((size_t)m->nmuscles, sizeof *T1);
    ENSURE(T1);
    double rest_dev = 0, min_rate = 1e9, q_5 = 0, q_6 = 0, q_min_after = 1e9;
    long n = (long)llround(m->experiment.duration / m->experiment.timestep);
    for (long k = 0; k < n; k++) {
        ENSURE(sim_step(s) == 0);
        double q = RAD2DEG(s->flexion), t = s->time;
        if (t <= 1.0 + 1e-9) {
            rest_dev = fmax(rest_dev, fabs(q - 90));
            for (int i = 0; i < m->nmuscles; i++) T1[i] = s->muscle[i].tension;
        } else if (t <= 6.0 + 1e-9) {
            min_rate = fmin(min_rate, RAD2DEG(s->flexion_rate));
            if (t <= 5.0 + 1e-9) q_5 = q;
            q_6 = q;
        } else q_min_after = fmin(q_min_after, q);
    }
    double rise = q_6 - 90, q_end = RAD2DEG(s->flexion), worst_T = 0;
    for (int i = 0; i < m->nmuscles; i++) {
        double dT = fabs(s->muscle[i].tension - T1[i]);
        if (dT > fmax(0.5, 0.05 * T1[i])) worst_T = fmax(worst_T, dT);
    }
    printf("  at rest |q - 90| <= %.4f deg; rise %.2f deg; slowest rate while rising %.4f deg/s; last second of "
           "the impulse %.4f deg; end %.3f deg, lowest after %.3f deg; tensions off by %.3f N\n",
           rest_dev, rise, min_rate, q_6 - q_5, q_end, q_min_after, worst_T);
    ENSURE(rest_dev < 0.1);
    ENSURE(rise > 5);
    ENSURE(min_rate > -0.01);
    ENSURE(fabs(q_6 - q_5) < 0.02 * rise);
    ENSURE(fabs(q_end - 90) < 1.0);
    ENSURE(q_min_after > 89.5);
    ENSURE(worst_T == 0);
    free(T1);
    sim_destroy(s);
    model_free(m);
    free(m);
    return 0;
}

TEST_MAIN(test_criteria_agree_or_are_listed, test_paper_geometry_moment_arms, test_pronation_return_time_constant,
          test_physio_posture_balances_weight, test_physio_posture_is_stable, test_physio_impulse)
