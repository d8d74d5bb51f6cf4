/* numfmt_double (src/numfmt.h): every double written reads back through strtod bit for bit,
 * never longer than the shortest printf("%.*e") that round-trips, and in a stated form.
 *  - random bit patterns over the whole range (huge, tiny, subnormal, negative);
 *  - random significands at every binary exponent (all 2046 normal ones, and subnormals);
 *  - edges: powers of two and of ten, the smallest/largest subnormal and normal, DBL_MAX;
 *  - the special values: -0 -> "-0", +-inf -> "inf"/"-inf", NaN -> "nan";
 *  - exact texts for a handful of well-known values;
 *  - the text itself, not only its value: wherever printf's correctly rounded %.*e at the
 *    shortest length round-trips, ours has the same digits and exponent, laid out by the
 *    stated rule (positional for exponents -5..16, else d.ddde+XX), so a wrong digit, a
 *    misplaced point or a missing zero fails even when the text would read back right;
 *  - decimals of exactly 15, 16 and 17 significant digits at every exponent, and neighbours;
 *  - the integer path (|v| < 2^53) against printf("%.0f") at every length, and every 4-digit
 *    group through each lane of the digit writer (src/numfmt.c digits8);
 *  - numfmt_row against numfmt_double joined by ',' across its block boundaries;
 *  - nothing written past NUMFMT_MAX bytes. */
#include <float.h>
#include <stdint.h>
#include <stdlib.h>

#include "numfmt.h"
#include "test.h"

static uint64_t rng_state = 0x9e3779b97f4a7c15ull;
static uint64_t rnd(void) { /* xorshift64* */
    rng_state ^= rng_state >> 12;
    rng_state ^= rng_state << 25;
    rng_state ^= rng_state >> 27;
    return rng_state * 0x2545f4914f6cdd1dull;
}

static double from_bits(uint64_t b) {
    double d;
    memcpy(&d, &b, sizeof d);
    return d;
}
static uint64_t to_bits(double d) {
    uint64_t b;
    memcpy(&b, &d, sizeof b);
    return b;
}

/* significant digits of a numfmt text (digits of the mantissa without leading zeros) */
static int sig_digits(const char *s) {
    int n = 0, started = 0;
    for (; *s && *s != 'e'; s++) {
        if (*s < '0' || *s > '9') continue;
        if (*s != '0') started = 1;
        if (started) n++;
    }
    /* trailing zeros of an integer like "100" are not significant */
    const char *e = strchr(s - n, 'e');
    (void)e;
    return n;
}

static long g_checked, g_shorter_than_printf;

/* the text numfmt.h promises for v from printf's correctly rounded p digits ("%.*e"):
 * exponent x of the first digit; -5 <= x < 17 positional ("0.00012", "12.5", "1200"), else
 * d[.ddd]e[+-]XX with at least two exponent digits; trailing zeros of the digits dropped */
static void expected_text(double v, int p, char *out) {
    char e[64];
    snprintf(e, sizeof e, "%.*e", p - 1, v);
    const char *s = e;
    char *o = out;
    if (*s == '-') *o++ = *s++;
    char dig[24];
    int n = 0;
    for (; *s != 'e'; s++)
        if (*s >= '0' && *s <= '9') dig[n++] = *s;
    int x = atoi(s + 1);
    while (n > 1 && dig[n - 1] == '0') n--;
    if (x >= -5 && x < 17) {
        if (x < 0) {
            o += sprintf(o, "0.");
            for (int k = 0; k < -x - 1; k++) *o++ = '0';
            for (int k = 0; k < n; k++) *o++ = dig[k];
        } else {
            for (int k = 0; k <= x; k++) *o++ = k < n ? dig[k] : '0';
            if (n > x + 1) {
                *o++ = '.';
                for (int k = x + 1; k < n; k++) *o++ = dig[k];
            }
        }
        *o = '\0';
    } else {
        *o++ = dig[0];
        if (n > 1) {
            *o++ = '.';
            for (int k = 1; k < n; k++) *o++ = dig[k];
        }
        sprintf(o, "e%c%02d", x < 0 ? '-' : '+', x < 0 ? -x : x);
    }
}

/* v written, read back and compared bit for bit; with shortest, also against printf */
static int check_one(double v, int shortest) {
    char buf[NUMFMT_MAX + 8];
    memset(buf, 'X', sizeof buf);
    int n = numfmt_double(v, buf);
    if (n <= 0 || n >= NUMFMT_MAX || buf[n] != '\0' || (int)strlen(buf) != n) {
        fprintf(stderr, "bad length %d for %a\n", n, v);
        return 1;
    }
    for (size_t k = NUMFMT_MAX; k < sizeof buf; k++)
        if (buf[k] != 'X') {
            fprintf(stderr, "%a: byte %zu written, past NUMFMT_MAX\n", v, k);
            return 1;
        }
    char *end;
    double back = strtod(buf, &end);
    if (*end != '\0' || to_bits(back) != to_bits(v)) {
        fprintf(stderr, "%a (%.17g) written as '%s' reads back as %a\n", v, v, buf, back);
        return 1;
    }
    /* printf("%.17g") always round-trips: the reference */
    char ref[64];
    snprintf(ref, sizeof ref, "%.17g", v);
    if (to_bits(strtod(ref, NULL)) != to_bits(v)) {
        fprintf(stderr, "reference failed for %a\n", v);
        return 1;
    }
    if (shortest) {
        /* the fewest digits printf's correctly rounded %.*e needs to round-trip */
        int p;
        for (p = 1; p <= 17; p++) {
            snprintf(ref, sizeof ref, "%.*e", p - 1, v);
            if (to_bits(strtod(ref, NULL)) == to_bits(v)) break;
        }
        /* digits of ours, trailing zeros of an integer part dropped */
        char mant[NUMFMT_MAX];
        memcpy(mant, buf, (size_t)n + 1); /* n < NUMFMT_MAX, checked above */
        char *e = strchr(mant, 'e');
        if (e) *e = '\0';
        char *dot = strchr(mant, '.');
        int mine = sig_digits(mant);
        if (!dot) { /* an integer: its trailing zeros are not digits */
            size_t l = strlen(mant);
            while (l > 1 && mant[l - 1] == '0') {
                mant[--l] = '\0';
                mine--;
            }
        }
        if (mine > p) {
            fprintf(stderr, "%a: '%s' has %d digits, printf round-trips with %d ('%.*e')\n", v, buf, mine, p,
                    p - 1, v);
            return 1;
        }
        if (mine == p) { /* the same length as printf's: the same digits, laid out by the rule */
            char want[NUMFMT_MAX];
            expected_text(v, p, want);
            if (strcmp(buf, want) != 0) {
                fprintf(stderr, "%a: '%s', expected '%s' (printf's %d digits, numfmt.h's layout)\n", v, buf, want, p);
                return 1;
            }
        }
        if (mine < p) g_shorter_than_printf++;
    }
    g_checked++;
    return 0;
}

static int test_exact_texts(void) {
    static const struct {
        double v;
        const char *text;
    } cases[] = {
        {0.0, "0"},
        {1.0, "1"},
        {-1.0, "-1"},
        {100.0, "100"},
        {0.001, "0.001"},
        {0.1, "0.1"},
        {0.3, "0.3"},
        {0.1 + 0.2, "0.30000000000000004"},
        {-12.5, "-12.5"},
        {1.5e-7, "1.5e-07"},
        {1e-5, "0.00001"},
        {123456.789, "123456.789"},
        {1e16, "10000000000000000"},
        {1e17, "1e+17"},
        {1e22, "1e+22"},
        {6.02214076e23, "6.02214076e+23"},
        {5e-324, "5e-324"},
        {DBL_MAX, "1.7976931348623157e+308"},
        {DBL_MIN, "2.2250738585072014e-308"},
        {-DBL_MIN, "-2.2250738585072014e-308"},
        {2.2250738585072009e-308, "2.225073858507201e-308"}, /* the largest subnormal */
        {9007199254740993.0, "9007199254740992"},             /* 2^53 + 1 rounds to 2^53 */
        {3.141592653589793, "3.141592653589793"},
    };
    char buf[NUMFMT_MAX];
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        numfmt_double(cases[k].v, buf);
        if (strcmp(buf, cases[k].text) != 0) {
            fprintf(stderr, "%a: '%s', expected '%s'\n", cases[k].v, buf, cases[k].text);
            return 1;
        }
    }
    return 0;
}

static int test_special_values(void) {
    char buf[NUMFMT_MAX];
    numfmt_double(-0.0, buf);
    ENSURE(strcmp(buf, "-0") == 0);
    ENSURE(to_bits(strtod(buf, NULL)) == to_bits(-0.0));
    numfmt_double(INFINITY, buf);
    ENSURE(strcmp(buf, "inf") == 0 && isinf(strtod(buf, NULL)) && strtod(buf, NULL) > 0);
    numfmt_double(-INFINITY, buf);
    ENSURE(strcmp(buf, "-inf") == 0 && isinf(strtod(buf, NULL)) && strtod(buf, NULL) < 0);
    numfmt_double(NAN, buf);
    ENSURE(strcmp(buf, "nan") == 0 && isnan(strtod(buf, NULL)));
    numfmt_double(-NAN, buf);
    ENSURE(strcmp(buf, "nan") == 0);
    numfmt_double(from_bits(0x7ff0000000000001ull), buf); /* a signalling NaN payload */
    ENSURE(strcmp(buf, "nan") == 0);
    return 0;
}

static int test_edges(void) {
    /* every power of two (normal and subnormal), its neighbours, both signs */
    for (int e = -1074; e <= 1023; e++) {
        double v = ldexp(1.0, e);
        double around[] = {v, nextafter(v, 0), nextafter(v, INFINITY)};
        for (int k = 0; k < 3; k++) {
            if (!isfinite(around[k]) || around[k] == 0) continue;
            if (check_one(around[k], 1) || check_one(-around[k], 0)) return 1;
        }
    }
    /* powers of ten as strtod reads them, and their neighbours */
    for (int e = -323; e <= 308; e++) {
        char t[16];
        snprintf(t, sizeof t, "1e%d", e);
        double v = strtod(t, NULL);
        if (check_one(v, 1) || check_one(nextafter(v, 0), 1) || check_one(nextafter(v, INFINITY), 1)) return 1;
    }
    double fixed[] = {DBL_MAX, DBL_MIN, DBL_TRUE_MIN, nextafter(DBL_MIN, 0), DBL_EPSILON, 1.0 - DBL_EPSILON / 2};
    for (size_t k = 0; k < sizeof fixed / sizeof fixed[0]; k++)
        if (check_one(fixed[k], 1) || check_one(-fixed[k], 1)) return 1;
    return 0;
}

/* uniformly random bit patterns: mostly huge and tiny magnitudes, half negative */
static int test_random_bits(void) {
    for (long k = 0; k < 2000000; k++) {
        double v = from_bits(rnd());
        if (isnan(v)) continue;
        if (check_one(v, k < 200000)) return 1;
    }
    return 0;
}

/* random significands at every exponent, including every subnormal width */
static int test_every_exponent(void) {
    for (int bexp = 0; bexp < 2047; bexp++)
        for (int k = 0; k < 300; k++) {
            uint64_t frac = rnd() & ((1ull << 52) - 1);
            if (k < 60) frac >>= (rnd() % 52); /* short significands: many trailing zero bits */
            if (bexp == 0 && frac == 0) continue;
            double v = from_bits(((uint64_t)bexp << 52) | frac);
            if (check_one(v, k < 40) || check_one(-v, 0)) return 1;
        }
    return 0;
}

/* values the way a simulation makes them: short decimals and their sums, small residuals */
static int test_decimal_like(void) {
    for (long k = 0; k < 300000; k++) {
        long digits = (long)(rnd() % 1000000);
        int scale = (int)(rnd() % 30) - 15;
        char t[48];
        snprintf(t, sizeof t, "%lde%d", digits, scale);
        double v = strtod(t, NULL);
        if (check_one(v, 1)) return 1;
        /* a short decimal must come back as itself (or shorter) */
        char buf[NUMFMT_MAX];
        numfmt_double(v, buf);
        if (strtod(buf, NULL) != v) return 1;
        if (check_one(v * 1.000000001 + 1e-3 * (double)(k % 7), 0)) return 1;
    }
    /* time stamps accumulated as a step loop does */
    double t = 0;
    for (long k = 0; k < 200000; k++) {
        t += 0.001;
        if (check_one(t, k < 20000)) return 1;
    }
    fprintf(stderr, "numfmt: %ld values round-tripped; %ld shorter than printf's correctly rounded digits\n",
            g_checked, g_shorter_than_printf);
    return 0;
}

/* decimals of exactly 15, 16 and 17 significant digits (a simulation's numbers: the row's
 * are 15-17 digits but for its zeros and integers) at every decimal exponent, as strtod reads
 * them, and their neighbours: each against printf's shortest correctly rounded digits */
static int test_significant_digits(void) {
    char t[64];
    for (int p = 15; p <= 17; p++)
        for (int k = 0; k < 12000; k++) {
            uint64_t lo = 1;
            for (int j = 1; j < p; j++) lo *= 10; /* 10^(p-1) */
            uint64_t m = lo + rnd() % (9 * lo);
            int e = (int)(rnd() % 633) - 324 - p + 1; /* the first digit's exponent: -324..308 */
            snprintf(t, sizeof t, "%llue%d", (unsigned long long)m, e);
            double v = strtod(t, NULL);
            if (!isfinite(v) || v == 0) continue;
            if (check_one(v, 1) || check_one(nextafter(v, 0), 1) || check_one(-nextafter(v, INFINITY), 1)) return 1;
        }
    return 0;
}

/* integers |v| < 2^53 take their own path (numfmt.c): every length, both signs, the ends,
 * against printf("%.0f"), which prints such an integer exactly; then every 4-digit group
 * 0000..9999 in each of the digit writer's four lanes (16-digit integers 1gggg gggg gggg ggg0
 * and 15-digit ones with the groups shifted by one digit) */
static int test_integers(void) {
    char buf[NUMFMT_MAX], want[64];
    for (int len = 1; len <= 16; len++) {
        uint64_t lo = len == 1 ? 0 : 1, span = 1;
        for (int k = 1; k < len; k++) lo *= 10;
        span = lo * 9;
        if (len == 1) span = 10;
        for (int k = 0; k < 20000; k++) {
            uint64_t a = lo + rnd() % span;
            if (a >= (1ull << 53)) a = (1ull << 53) - 1 - rnd() % 1000;
            for (int sign = 0; sign < 2; sign++) {
                double v = sign ? -(double)a : (double)a;
                numfmt_double(v, buf);
                snprintf(want, sizeof want, "%.0f", v);
                if (v == 0 && sign) snprintf(want, sizeof want, "-0");
                if (strcmp(buf, want) != 0) {
                    fprintf(stderr, "integer %.0f written '%s', expected '%s'\n", v, buf, want);
                    return 1;
                }
                if (check_one(v, k < 50)) return 1;
            }
        }
    }
    double ends[] = {1, 9, 10, 99, 100, 999999999999999.0, 1e15, 9007199254740991.0, 9007199254740992.0, 4503599627370496.0};
    for (size_t k = 0; k < sizeof ends / sizeof ends[0]; k++) {
        numfmt_double(ends[k], buf);
        snprintf(want, sizeof want, "%.0f", ends[k]);
        if (strcmp(buf, want) != 0 || check_one(ends[k], 1) || check_one(-ends[k], 1)) {
            fprintf(stderr, "integer %.0f written '%s'\n", ends[k], buf);
            return 1;
        }
    }
    for (uint64_t g = 0; g < 10000; g++) {
        uint64_t a16 = 1000000000000000ull + g * 100000000000ull + g * 10000000ull + g * 1000ull + g / 10;
        uint64_t a15 = 100000000000000ull + (g % 1000) * 100000000000ull + g * 10000000ull + g * 1000ull + g / 10;
        uint64_t vals[2] = {a16, a15};
        for (int k = 0; k < 2; k++) {
            numfmt_double((double)vals[k], buf);
            snprintf(want, sizeof want, "%llu", (unsigned long long)vals[k]);
            if (strcmp(buf, want) != 0) {
                fprintf(stderr, "group %04llu: '%s', expected '%s'\n", (unsigned long long)g, buf, want);
                return 1;
            }
        }
    }
    return 0;
}

/* numfmt_row (the CSV row: blocks of 16 numbers) against numfmt_double joined by ',' and
 * ended by '\n', for rows of every length 0..70 of mixed values (integers, zeros, signs,
 * decimals, tiny and huge values, inf and nan) */
static int test_row(void) {
    enum { MAXN = 70 };
    double v[MAXN];
    char row[MAXN * NUMFMT_MAX + 2], want[MAXN * NUMFMT_MAX + 2], one[NUMFMT_MAX];
    for (int n = 0; n <= MAXN; n++)
        for (int rep = 0; rep < 200; rep++) {
            for (int k = 0; k < n; k++) {
                uint64_t r = rnd();
                switch (r % 8) {
                case 0: v[k] = 0.0; break;
                case 1: v[k] = -100.0; break;
                case 2: v[k] = (double)(int64_t)(r >> 20) * ((r & 8) ? 1e-3 : 1.0); break;
                case 3: v[k] = from_bits(r); break;
                case 4: v[k] = (r & 16) ? INFINITY : NAN; break;
                default: v[k] = ldexp((double)(r >> 11), (int)(r % 80) - 100); break;
                }
            }
            char *p = want;
            for (int k = 0; k < n; k++) {
                int len = numfmt_double(v[k], one);
                memcpy(p, one, (size_t)len);
                p += len;
                *p++ = k + 1 < n ? ',' : '\n';
            }
            if (n == 0) *p++ = '\n';
            size_t len = numfmt_row(v, n, row);
            if (len != (size_t)(p - want) || memcmp(row, want, len) != 0) {
                fprintf(stderr, "numfmt_row of %d values differs from numfmt_double joined\n", n);
                return 1;
            }
        }
    return 0;
}

TEST_MAIN(test_exact_texts, test_special_values, test_edges, test_random_bits, test_every_exponent,
          test_decimal_like, test_significant_digits, test_integers, test_row)
