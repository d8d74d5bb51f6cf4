/* The physiological arm (scenes/elbow_hill.yaml) against published data (issue 13, items 6 and
 * 7). The data sets, each with its citation and where its numbers were read, are the CSV files
 * of tests/data/published/ (their header comments); this test reads them.
 *
 * 1. Moment arms over flexion, forearm neutral, every muscle every 15 deg from 0 to 135 deg,
 *    against Pigeon, Yahia & Feldman 1996 (J Biomech 29:1365, Table 2: polynomial fits of
 *    published moment-arm data, mid-pronated forearm) and Murray, Delp & Buchanan 1995 (J
 *    Biomech 28:513, Fig. 4, forearm neutral: the male specimen's measured brachialis and the
 *    model curves of biceps, brachialis, brachioradialis and triceps). No source gives a spread
 *    per angle, so the spread is the range of the published curves at that angle, widened by
 *    0.2 cm (ours: reading the figures, rounding); the anconeus has one source (Pigeon), so only
 *    the 0.2 cm. The supinator and pronator teres: no published flexion moment arm was read, so
 *    they are printed, not compared; the pronator quadratus spans radius and ulna only, so its
 *    flexion moment arm is zero (a closed form, asserted).
 * 2. Passive elbow moment (every muscle at activation 0, flexion locked, forearm neutral, no
 *    gravity) against Wiegner & Watts 1986 (J Neurol Neurosurg Psychiatry 49:1171, 19 normal
 *    subjects): the relaxed elbow's neutral angle (no passive moment) 73 +/- 10 deg of flexion
 *    (107 +/- 10 deg included angle), and its passive stiffness 0.40-1.8 N m/rad.
 * 3. Maximum isometric flexion and extension moments versus angle (flexors, resp. extensors, at
 *    excitation 1 for 0.4 s, the others at the minimum activation 0.01; flexion locked, forearm
 *    locked at neutral, no gravity; each muscle's tendon as the scene sets it, rigid) within
 *    25 % of the measured curves of Amis et al. and of Buchanan et al. as reproduced in Holzbaur,
 *    Murray & Delp 2005 (Ann Biomed Eng 33:829, Fig. 5A; shoulder, forearm and wrist neutral), at
 *    each published angle. The elbow muscles' tendon slack lengths are fitted to Amis' points
 *    (tests/tools/fit_strength.py); Buchanan's are held out: compared, never fitted.
 * 4. The elbow muscles' maximum isometric forces, optimal fibre lengths and pennation are
 *    MoBL-ARMS' (Saul et al. 2015; tests/data/published/mobl_arms_elbow_muscles.csv).
 *
 * As tests/test_paper.c: a comparison point not in `expected_deviations` must agree; one in it
 * must deviate (its reason says why). The test fails both when an agreeing point starts to
 * deviate and when a listed deviation starts to agree (then take it off the list and update the
 * README, "Testing the physiological arm"), and when a listed deviation is no longer compared.
 * Each test prints its table, published against ours. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "run.h"
#include "sim.h"
#include "test.h"

#define DATA_DIR "tests/data/published/"
#define DEG2RAD_(d) ((d)*3.14159265358979323846 / 180.0)

/* ---------------------------------------------------------------------------------------------
 * expected deviations and the agree-or-listed check
 * ------------------------------------------------------------------------------------------- */

typedef struct {
    const char *set;  /* "moment_arm", "passive", "max_Amis", "max_Buchanan" */
    const char *what; /* muscle, or quantity / direction */
    double at_deg;    /* elbow flexion [deg] */
    const char *why;
} ExpectedDeviation;

static const ExpectedDeviation expected_deviations[] = {
    /* moment arms [cm] (paths of scenes/elbow_hill.yaml fitted to Pigeon 1996; Murray 1995 held out
     * except for the anconeus and brachioradialis, whose ranking used the band of both):
     * none */
    /* maximum isometric moments [N m]: Amis is the set the tendon slack lengths were fitted to
     * (tests/tools/fit_strength.py), Buchanan is held out */
    {"max_Amis", "flexion", 0,
     "27 N m against 52 (limit 39): every flexor at the peak of its force-length curve would give 27.6 N m "
     "on these moment arms and MoBL-ARMS forces"},
    {"max_Amis", "flexion", 12, "32 N m against 58 (limit 43.5): at most 32.7 N m with every flexor at fL = 1"},
    {"max_Buchanan", "flexion", 40, "62 N m against 45: ours rises faster from extension (Amis' curve does too)"},
    {"max_Buchanan", "flexion", 50, "71 N m against 55: as at 40 deg"},
    {"max_Buchanan", "extension", 20,
     "48 N m against 20: Buchanan's extension rises from 20 N m near extension where Amis' is 39"},
    {"max_Buchanan", "extension", 30, "50 N m against 23: as at 20 deg"},
    {"max_Buchanan", "extension", 40, "50 N m against 30: as at 20 deg"},
    {"max_Buchanan", "extension", 50, "49 N m against 36: as at 20 deg"},
    /* passive */
    {"passive", "stiffness_at_73", 73,
     "the only passive elasticity is the muscles' fibres, none beyond optimal length from 53 to 102 deg: no "
     "ligament, capsule or skin stiffness"},
};
#define NEXPECTED (int)(sizeof expected_deviations / sizeof expected_deviations[0])

static int g_used[NEXPECTED];
static int g_bad, g_agree, g_points, g_on_limit;
/* [unit of the comparison] a value this close to either end of its band is "on the limit":
 * neither agreement nor deviation (the strength points: 0.5 N m, a sixth of the digitization's
 * +/-3 N m; the fit puts several points near 25 %, where a 0.1 N m change would flip a verdict) */
static double g_limit_margin;

static int expected_index(const char *set, const char *what, double at) {
    for (int k = 0; k < NEXPECTED; k++)
        if (!strcmp(expected_deviations[k].set, set) && !strcmp(expected_deviations[k].what, what) &&
            fabs(expected_deviations[k].at_deg - at) < 1e-9)
            return k;
    return -1;
}

static void reset_counts(void) { g_bad = g_agree = g_points = g_on_limit = 0; }

/* one comparison point: published value `paper` (its spread [lo, hi]), ours */
static void check(const char *set, const char *what, double at, double paper, double lo, double hi,
                  double ours, const char *unit) {
    int ok = ours >= lo && ours <= hi, k = expected_index(set, what, at);
    if (g_limit_margin > 0 && (fabs(ours - lo) <= g_limit_margin || fabs(ours - hi) <= g_limit_margin)) {
        g_points++;
        g_on_limit++;
        if (k >= 0) {
            g_used[k] = 1;
            g_bad++;
            printf("  FAIL  %-16s %5.0f deg  ours %8.2f is now on the limit of [%.2f, %.2f] %s: take it off "
                   "expected_deviations\n", what, at, ours, lo, hi, unit);
        } else
            printf("  on the limit %-10s %5.0f deg  published %8.2f [%7.2f, %7.2f]  ours %8.2f %s (within %.2f %s "
                   "of the band's end: neither agrees nor deviates)\n",
                   what, at, paper, lo, hi, ours, unit, g_limit_margin, unit);
        return;
    }
    g_points++;
    g_agree += ok;
    if (k >= 0) g_used[k] = 1;
    if (k >= 0 && ok) {
        g_bad++;
        printf("  FAIL  %-16s %5.0f deg  ours %8.2f now AGREES with %.2f [%.2f, %.2f] %s: take it off "
               "expected_deviations in tests/test_published_arm.c and update the README\n",
               what, at, ours, paper, lo, hi, unit);
    } else if (k < 0 && !ok) {
        g_bad++;
        printf(
            "  FAIL  %-16s %5.0f deg  ours %8.2f DEVIATES from %.2f [%.2f, %.2f] %s and is not an expected "
            "deviation (a regression, or list it with the reason)\n",
            what, at, ours, paper, lo, hi, unit);
    } else {
        printf("  %-8s %-16s %5.0f deg  published %8.2f [%7.2f, %7.2f]  ours %8.2f %s%s%s%s\n",
               ok ? "agrees" : "deviates", what, at, paper, lo, hi, ours, unit, k >= 0 ? "  (expected: " : "",
               k >= 0 ? expected_deviations[k].why : "", k >= 0 ? ")" : "");
    }
}

/* every listed deviation of `set` was compared */
static int stale_deviations(const char *set) {
    int n = 0;
    for (int k = 0; k < NEXPECTED; k++)
        if (!strcmp(expected_deviations[k].set, set) && !g_used[k]) {
            printf("  FAIL  listed deviation %s %s at %.0f deg was not compared: take it off the list\n", set,
                   expected_deviations[k].what, expected_deviations[k].at_deg);
            n++;
        }
    return n;
}

/* ---------------------------------------------------------------------------------------------
 * the CSV files of tests/data/published: '#' lines are comments, the first other line the header
 * ------------------------------------------------------------------------------------------- */

#define MAXCOLS 8
typedef int (*CsvRow)(char **col, int ncol, void *ctx);

static int read_csv(const char *name, CsvRow row, void *ctx) {
    char path[256], line[512];
    snprintf(path, sizeof path, DATA_DIR "%s", name);
    FILE *f = fopen(path, "r");
    if (!f) {
        fprintf(stderr, "cannot open %s (run from the source directory)\n", path);
        return -1;
    }
    int header = 1, rows = 0;
    while (fgets(line, sizeof line, f)) {
        line[strcspn(line, "\r\n")] = 0;
        if (line[0] == '#' || line[0] == 0) continue;
        if (header) {
            header = 0;
            continue;
        }
        char *col[MAXCOLS];
        int n = 0;
        for (char *p = line; n < MAXCOLS;) {
            col[n++] = p;
            char *c = strchr(p, ',');
            if (!c) break;
            *c = 0;
            p = c + 1;
        }
        if (row(col, n, ctx)) {
            fprintf(stderr, "%s: bad row %d\n", path, rows + 1);
            fclose(f);
            return -1;
        }
        rows++;
    }
    fclose(f);
    return rows;
}

static int number(const char *s, double *v) {
    char *end;
    *v = strtod(s, &end);
    return end == s || *end != 0;
}

/* ---------------------------------------------------------------------------------------------
 * 1. moment arms
 * ------------------------------------------------------------------------------------------- */

/* Pigeon et al. 1996 Table 2: MA [mm] = c0 + c1 1e-1 q + c2 1e-3 q^2 + ... + c5 1e-9 q^5, q [deg] */
typedef struct {
    char name[8];
    double c[6];
} PigeonRow;
typedef struct {
    PigeonRow r[8];
    int n;
} Pigeon;

static int pigeon_row(char **col, int ncol, void *ctx) {
    Pigeon *p = ctx;
    if (ncol != 7 || p->n >= 8) return 1;
    PigeonRow *r = &p->r[p->n++];
    snprintf(r->name, sizeof r->name, "%s", col[0]);
    for (int i = 0; i < 6; i++)
        if (number(col[i + 1], &r->c[i])) return 1;
    return 0;
}

static double pigeon_cm(const Pigeon *p, const char *muscle, double q_deg, int *found) {
    static const double scale[6] = {1, 1e-1, 1e-3, 1e-5, 1e-7, 1e-9};
    for (int k = 0; k < p->n; k++)
        if (!strcmp(p->r[k].name, muscle)) {
            double mm = 0, qp = 1;
            for (int i = 0; i < 6; i++, qp *= q_deg) mm += p->r[k].c[i] * scale[i] * qp;
            *found = 1;
            return mm / 10.0;
        }
    *found = 0;
    return 0;
}

/* Murray et al. 1995 Fig. 4 (digitized): panel, muscle, deg, cm */
typedef struct {
    char panel[8], muscle[8];
    double deg, cm;
} MurrayRow;
typedef struct {
    MurrayRow r[160];
    int n;
} Murray;

static int murray_row(char **col, int ncol, void *ctx) {
    Murray *m = ctx;
    if (ncol != 4 || m->n >= 160) return 1;
    MurrayRow *r = &m->r[m->n++];
    snprintf(r->panel, sizeof r->panel, "%s", col[0]);
    snprintf(r->muscle, sizeof r->muscle, "%s", col[1]);
    return number(col[2], &r->deg) || number(col[3], &r->cm);
}

typedef struct {
    const char *ours, *pigeon, *murray; /* murray NULL: not in Fig. 4 */
} ArmSource;

static int test_moment_arms_vs_published(void) {
    static Pigeon pig;
    static Murray mur;
    pig.n = mur.n = 0;
    ENSURE(read_csv("pigeon1996_elbow_moment_arms.csv", pigeon_row, &pig) == 5);
    ENSURE(read_csv("murray1995_fig4_moment_arms.csv", murray_row, &mur) == 127);
    int found = 0;
    /* the polynomial as printed, by hand at 90 deg: 14.660 + 40.790 + 14.618 - 21.785 mm */
    ENSURE_NEAR(pigeon_cm(&pig, "BB", 90, &found), 4.8283, 1e-4);
    ENSURE(found);

    const char *sets[] = {"experiment.initial={flexion_deg: 0, pronation_deg: 0}"};
    ElbowModel *m = calloc(1, sizeof *m);
    ENSURE(m);
    ElbowError err = {0, ""};
    ENSURE(run_load_model("scenes/elbow_hill.yaml", sets, 1, m, &err) == 0);
    long rows = run_moment_arms(m, 0, 15.0, NULL, NULL, 0, &err);
    ENSURE(rows >= 10);
    double *q = calloc((size_t)rows, sizeof *q),
           *arms = calloc((size_t)rows * (size_t)m->nmuscles, sizeof *arms);
    ENSURE(q && arms);
    ENSURE(run_moment_arms(m, 0, 15.0, q, arms, rows, &err) == rows);

    const ArmSource src[] = {
        {"biceps_radius", "BB", "BIC"}, {"biceps_ulna", "BB", "BIC"}, {"brachialis", "BS", "BRA"},
        {"triceps", "TB", "TRI"},       {"anconeus", "AN", NULL},     {"brachioradialis", "BR", "BRD"},
    };
    const double margin = 0.2; /* cm */
    reset_counts();
    printf("  moment arms [cm], forearm neutral; published: Pigeon 1996 and Murray 1995 Fig. 4 (range + 0.2 "
           "cm)\n");
    for (size_t j = 0; j < sizeof src / sizeof src[0]; j++) {
        int i = model_find_muscle(m, src[j].ours);
        ENSURE(i >= 0);
        for (long r = 0; r < rows; r++) {
            double deg = q[r] * 180.0 / 3.14159265358979323846;
            if (deg > 135.0 + 1e-6) break;
            double v[4], sum = 0;
            int nv = 0;
            v[nv] = pigeon_cm(&pig, src[j].pigeon, deg, &found);
            ENSURE(found);
            nv++;
            for (int k = 0; src[j].murray && k < mur.n; k++)
                if (!strcmp(mur.r[k].muscle, src[j].murray) && fabs(mur.r[k].deg - deg) < 1e-6)
                    v[nv++] = mur.r[k].cm;
            double lo = v[0], hi = v[0];
            for (int k = 0; k < nv; k++) lo = fmin(lo, v[k]), hi = fmax(hi, v[k]), sum += v[k];
            check("moment_arm", src[j].ours, deg, sum / nv, lo - margin, hi + margin,
                  100.0 * arms[r * m->nmuscles + i], "cm");
        }
    }
    /* not compared: no published flexion moment arm read; the pronator quadratus: zero */
    for (long r = 0; r < rows; r++) {
        double deg = q[r] * 180.0 / 3.14159265358979323846;
        if (deg > 135.0 + 1e-6) break;
        printf("  (no published value) %5.0f deg  supinator %6.2f  pronator_teres %6.2f cm\n", deg,
               100.0 * arms[r * m->nmuscles + model_find_muscle(m, "supinator")],
               100.0 * arms[r * m->nmuscles + model_find_muscle(m, "pronator_teres")]);
        int pq = model_find_muscle(m, "pronator_quadratus");
        ENSURE(pq >= 0);
        ENSURE(fabs(arms[r * m->nmuscles + pq]) < 1e-9);
    }
    printf("  %d of %d moment-arm points agree\n", g_agree, g_points);
    int bad = g_bad + stale_deviations("moment_arm");
    free(q);
    free(arms);
    model_free(m);
    free(m);
    ENSURE(bad == 0);
    return 0;
}

/* ---------------------------------------------------------------------------------------------
 * 2.-3. moments with the elbow locked (as tests/test_physio_arm.c measures them)
 * ------------------------------------------------------------------------------------------- */

static ElbowModel g_model;

/* net elbow moment [N m] (> 0 flexing) with flexion locked at q [deg] and the forearm at
 * neutral, no gravity, after `settle` s at excitation u_flex of the flexors (moment arm > 0 at
 * q) and u_ext of the others; `extra` an override (NULL: none) */
static int locked_moment(double q, double u_flex, double u_ext, const char *extra, double settle,
                         double *moment) {
    char lock[96], init[96];
    snprintf(lock, sizeof lock, "experiment.lock={flexion_deg: %.6g, pronation_deg: 0}", q);
    snprintf(init, sizeof init, "experiment.initial={flexion_deg: %.6g, pronation_deg: 0}", q);
    const char *sets[] = {lock, init, "experiment.gravity=[0, 0, 0]", "experiment.stimuli=null",
                          extra ? extra : "experiment.duration=1"};
    ElbowError err = {0, ""};
    model_free(&g_model);
    if (run_load_model("scenes/elbow_hill.yaml", sets, 5, &g_model, &err)) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    SimState *s = sim_create(&g_model, &err);
    if (!s) return 1;
    sim_stage_geometry(s);
    for (int i = 0; i < g_model.nmuscles; i++)
        s->input_excitation[i] = s->muscle[i].moment_arm[0] > 0.0 ? u_flex : u_ext;
    long n = (long)llround(settle / g_model.experiment.timestep);
    for (long k = 0; k < n; k++)
        if (sim_step(s)) {
            sim_destroy(s);
            return 1;
        }
    double mm = 0.0;
    for (int i = 0; i < g_model.nmuscles; i++) mm += s->muscle[i].tension * s->muscle[i].moment_arm[0];
    *moment = mm;
    sim_destroy(s);
    return 0;
}

static double passive_at(double q) {
    double mm = NAN;
    if (locked_moment(q, 0.0, 0.0, "model.muscle_defaults.hill_flv.min_activation=0", 0.3, &mm)) return NAN;
    return mm;
}

typedef struct {
    double neutral_lo, neutral_hi, k_lo, k_hi;
    int have;
} Wiegner;

static int wiegner_row(char **col, int ncol, void *ctx) {
    Wiegner *w = ctx;
    if (ncol != 5) return 1;
    double lo, hi;
    if (number(col[2], &lo) || number(col[3], &hi)) return 1;
    if (!strcmp(col[0], "neutral_flexion")) w->neutral_lo = lo, w->neutral_hi = hi, w->have |= 1;
    else if (!strcmp(col[0], "stiffness_at_neutral")) w->k_lo = lo, w->k_hi = hi, w->have |= 2;
    return 0;
}

static int test_passive_moment_vs_wiegner(void) {
    Wiegner w = {0, 0, 0, 0, 0};
    ENSURE(read_csv("wiegner1986_passive_elbow.csv", wiegner_row, &w) == 3);
    ENSURE(w.have == 3);
    /* the passive moment every degree; its neutral: where it is zero (|M| < 1e-3 N m) or
     * changes sign from flexing to extending */
    double M[146], zlo = NAN, zhi = NAN;
    printf("  passive moment [N m] (activation 0), flexion 0-145 deg every 5 deg:\n ");
    for (int d = 0; d <= 145; d++) {
        M[d] = passive_at(d);
        ENSURE(!isnan(M[d]));
        if (d % 5 == 0) printf(" %d:%.3f", d, M[d]);
        int zero = fabs(M[d]) < 1e-3 || (d > 0 && M[d - 1] > 0 && M[d] < 0);
        if (zero) {
            if (isnan(zlo)) zlo = d;
            zhi = d;
        }
    }
    printf("\n");
    ENSURE(!isnan(zlo));
    double mid = 0.5 * (w.neutral_lo + w.neutral_hi);
    /* stiffness -dM/dq at the published mean neutral angle, over +-5 deg */
    double K = -(passive_at(mid + 5) - passive_at(mid - 5)) / DEG2RAD_(10.0);
    double Kmax = 0;
    for (int d = (int)w.neutral_lo; d < (int)w.neutral_hi; d++)
        Kmax = fmax(Kmax, -(M[d + 1] - M[d]) / DEG2RAD_(1.0));
    reset_counts();
    printf("  neutral: passive moment zero from %.0f to %.0f deg flexion; published 73 +/- 10 deg "
           "(Wiegner & Watts 1986, 107 +/- 10 deg included angle)\n",
           zlo, zhi);
    /* the model rests, with no passive moment, anywhere in [zlo, zhi]: compared is the angle of
     * that range nearest the published mean, against the mean +- SD */
    double nearest = fmin(fmax(mid, zlo), zhi);
    check("passive", "neutral_angle", mid, mid, w.neutral_lo, w.neutral_hi, nearest, "deg");
    printf("  stiffness at %.0f deg %.3f N m/rad (largest over %.0f-%.0f deg: %.3f); published %.2f-%.2f N "
           "m/rad\n",
           mid, K, w.neutral_lo, w.neutral_hi, Kmax, w.k_lo, w.k_hi);
    check("passive", "stiffness_at_73", mid, 0.5 * (w.k_lo + w.k_hi), w.k_lo, w.k_hi, K, "N m/rad");
    int bad = g_bad + stale_deviations("passive");
    ENSURE(bad == 0);
    return 0;
}

/* Holzbaur et al. 2005 Fig. 5A measured curves: source, direction, deg, N m */
typedef struct {
    char source[12];
    int flexion;
    double deg, nm;
} StrengthRow;
typedef struct {
    StrengthRow r[64];
    int n;
} Strength;

static int strength_row(char **col, int ncol, void *ctx) {
    Strength *s = ctx;
    if (ncol != 4 || s->n >= 64) return 1;
    StrengthRow *r = &s->r[s->n++];
    snprintf(r->source, sizeof r->source, "%s", col[0]);
    if (!strcmp(col[1], "flexion")) r->flexion = 1;
    else if (!strcmp(col[1], "extension")) r->flexion = 0;
    else return 1;
    return number(col[2], &r->deg) || number(col[3], &r->nm);
}

static int test_max_isometric_vs_holzbaur_fig5a(void) {
    static Strength st;
    st.n = 0;
    ENSURE(read_csv("holzbaur2005_fig5a_max_isometric_moments.csv", strength_row, &st) == 38);
    reset_counts();
    g_limit_margin = 0.5; /* N m */
    printf("  maximum isometric moment [N m] (> 0 flexing), published within 25 %%:\n");
    for (int k = 0; k < st.n; k++) {
        const StrengthRow *r = &st.r[k];
        double mm = 0;
        ENSURE(locked_moment(r->deg, r->flexion ? 1.0 : 0.0, r->flexion ? 0.0 : 1.0, NULL, 0.4, &mm) == 0);
        char set[24], what[24];
        snprintf(set, sizeof set, "max_%s", r->source);
        snprintf(what, sizeof what, "%s", r->flexion ? "flexion" : "extension");
        double lo = r->nm - 0.25 * fabs(r->nm), hi = r->nm + 0.25 * fabs(r->nm);
        printf("  [%s] ", r->source);
        check(set, what, r->deg, r->nm, lo, hi, mm, "N m");
    }
    printf("  %d of %d strength points agree, %d on the limit (within %.1f N m of 25 %%)\n", g_agree, g_points,
           g_on_limit, g_limit_margin);
    g_limit_margin = 0;
    int bad = g_bad + stale_deviations("max_Amis") + stale_deviations("max_Buchanan");
    ENSURE(bad == 0);
    return 0;
}

/* ---------------------------------------------------------------------------------------------
 * 4. the muscles' parameters are the cited model's (tests/data/published/mobl_arms_elbow_muscles.csv)
 * ------------------------------------------------------------------------------------------- */

/* MoBL-ARMS rows: muscle, F0 [N], lopt [m], lts [m], pennation [deg], scene muscle ("" none) */
typedef struct {
    char muscle[12], ours[24];
    double f0, lopt, pen_deg;
} MoblRow;
typedef struct {
    MoblRow r[16];
    int n;
} Mobl;

static int mobl_row(char **col, int ncol, void *ctx) {
    Mobl *t = ctx;
    double lts;
    if (ncol != 6 || t->n >= 16) return 1;
    MoblRow *r = &t->r[t->n++];
    snprintf(r->muscle, sizeof r->muscle, "%s", col[0]);
    snprintf(r->ours, sizeof r->ours, "%s", col[5]);
    return number(col[1], &r->f0) || number(col[2], &r->lopt) || number(col[3], &lts) || number(col[4], &r->pen_deg);
}

/* Every scene muscle a MoBL-ARMS row names has that row's maximum isometric force (the sum of
 * the rows naming it: the triceps' three heads), optimal fibre length and pennation (the
 * triceps: TRIlat's, equal to TRImed's). Tendon slack lengths are refitted (the scene's
 * comment), so not compared. The supinator keeps MyoArm's values (its row names no muscle). */
static int test_muscle_parameters_are_mobl_arms(void) {
    static Mobl t;
    t.n = 0;
    ENSURE(read_csv("mobl_arms_elbow_muscles.csv", mobl_row, &t) == 11);
    const char *sets[] = {"experiment.duration=1"};
    ElbowModel *m = calloc(1, sizeof *m);
    ENSURE(m);
    ElbowError err = {0, ""};
    ENSURE(run_load_model("scenes/elbow_hill.yaml", sets, 1, m, &err) == 0);
    int compared = 0;
    for (int i = 0; i < m->nmuscles; i++) {
        const HillFlvParams *p = &m->muscles[i].hill_flv;
        double f0 = 0.0, lopt = NAN, pen = NAN;
        int rows = 0;
        for (int k = 0; k < t.n; k++)
            if (!strcmp(t.r[k].ours, m->muscles[i].name)) {
                f0 += t.r[k].f0, rows++;
                if (rows == 1 || !strcmp(t.r[k].muscle, "TRIlat")) lopt = t.r[k].lopt, pen = t.r[k].pen_deg;
            }
        if (!rows) {
            printf("  %-18s no MoBL-ARMS row (F0 %.1f N, lopt %.4f m)\n", m->muscles[i].name, p->max_isometric_force,
                   p->optimal_fiber_length);
            continue;
        }
        printf("  %-18s F0 %8.2f N (MoBL-ARMS %8.2f)  lopt %.4f m (%.4f)  pennation %4.1f deg (%4.1f)\n",
               m->muscles[i].name, p->max_isometric_force, f0, p->optimal_fiber_length, lopt,
               p->pennation_angle * 180.0 / 3.14159265358979323846, pen);
        ENSURE_NEAR(p->max_isometric_force, f0, 1e-9);
        ENSURE_NEAR(p->optimal_fiber_length, lopt, 1e-12);
        ENSURE_NEAR(p->pennation_angle, DEG2RAD_(pen), 1e-12);
        compared++;
    }
    ENSURE(compared == 8);
    model_free(m);
    free(m);
    return 0;
}

static int test_cleanup(void) {
    model_free(&g_model);
    return 0;
}

TEST_MAIN(test_moment_arms_vs_published, test_passive_moment_vs_wiegner, test_max_isometric_vs_holzbaur_fig5a,
          test_muscle_parameters_are_mobl_arms,
          test_cleanup)
