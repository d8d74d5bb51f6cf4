/* src/numfmt.c's two ways to the shortest decimal against each other: decompose's fast path
 * (normal doubles that are not integers below 2^53 nor powers of two, through exp_pow: one
 * 64x128 product, the common lengths without a branch, no step back into the interval) must
 * give exactly decompose_general's digits, length and exponent, which tests/test_numfmt.c
 * checks against strtod and printf. This file includes numfmt.c to reach both.
 *  - every normal binary exponent (1..2046) with random significands: uniform ones, short
 *    ones (many trailing zero bits: exact decimals such as 0.375), and ones next to a
 *    power of two;
 *  - zeros, integers below 2^53 and their neighbours;
 *  - decimals of 1..17 significant digits at every decimal exponent, read by strtod, and
 *    their neighbours (the ties and near-ties of the rounding to the nearest);
 *  - the divisions by constants done as one product (numfmt.c div100 ... div1e8_small);
 *  - the fast path must have been taken for most of them, and with each of its lengths
 *    (k = 0, 1, 2 digits dropped from X, and the loop for k >= 3): otherwise this test would
 *    compare the general path with itself. */
#include "numfmt.c"

#include <float.h>
#include <math.h>
#include <stdlib.h>

#include "test.h"

static uint64_t rng_state = 0x243f6a8885a308d3ull;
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

static long g_compared, g_fast, g_fast_k[4];

/* decompose(v) == decompose_general(v), field by field; counts the fast path and its k */
static int same(double v) {
    Decimal a, b;
    memset(&a, 0x55, sizeof a);
    memset(&b, 0xaa, sizeof b);
    decompose(v, &a);
    decompose_general(v, &b);
    if (a.kind != b.kind || a.neg != b.neg || (a.kind == 0 && (a.c != b.c || a.n != b.n || a.x != b.x))) {
        fprintf(stderr, "%a (%.17g): fast path c=%llu n=%d x=%d, general c=%llu n=%d x=%d\n", v, v,
                (unsigned long long)a.c, a.n, a.x, (unsigned long long)b.c, b.n, b.x);
        return 1;
    }
    g_compared++;
    /* the fast path's condition, as decompose states it */
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    uint64_t frac = bits & ((1ull << 52) - 1);
    int bexp = (int)((bits >> 52) & 0x7ff);
    int integer = fabs(v) < 0x1p53 && (double)(int64_t)v == v;
    if (!integer && frac != 0 && !(exp_pow[bexp].general & (2 | (int32_t)(~frac & 1)))) {
        g_fast++;
        int k = a.x - a.n + 1 + exp_pow[bexp].q; /* x = k - q + n - 1 */
        g_fast_k[k < 3 ? k : 3]++;
    }
    return 0;
}

static int test_every_exponent(void) {
    char buf[NUMFMT_MAX];
    numfmt_double(0.5, buf); /* the tables */
    for (int bexp = 1; bexp < 0x7ff; bexp++)
        for (int k = 0; k < 8000; k++) {
            uint64_t frac = rnd() & ((1ull << 52) - 1);
            if (k % 4 == 1) frac = frac >> (rnd() % 53) << (rnd() % 53); /* short significands */
            if (k % 4 == 2) frac &= 0xff;                                 /* just above 2^e2 */
            if (k % 4 == 3) frac |= ((1ull << 52) - 1) ^ (rnd() & 0xff);  /* just below 2^(e2+1) */
            if (k % 2) frac &= ~1ull;                                     /* even: the tie rule */
            double v = from_bits(((uint64_t)bexp << 52) | frac);
            if (same(v) || same(-v)) return 1;
        }
    return 0;
}

/* zeros and integers: the fast path's own tests for them */
static int test_zeros_and_integers(void) {
    ENSURE(!same(0.0) && !same(-0.0));
    for (int e = 0; e < 53; e++)
        for (int k = 0; k < 2000; k++) {
            double a = ldexp(1.0, e) + (double)(rnd() % (1ull << (e < 40 ? e : 40)));
            if (same(a) || same(-a) || same(a + 0.5) || same(nextafter(a, 0))) return 1;
        }
    return 0;
}

static int test_decimals(void) {
    char t[64];
    for (int e = -330; e <= 310; e++)
        for (int k = 0; k < 1500; k++) {
            int digits = 1 + (int)(rnd() % 17);
            uint64_t m = rnd() % 100000000000000000ull;
            while (m >= 10 && m >= 1ull * (uint64_t)pow(10, digits)) m /= 10;
            snprintf(t, sizeof t, "%llue%d", (unsigned long long)m, e);
            double v = strtod(t, NULL);
            if (!isfinite(v)) continue;
            if (same(v) || same(nextafter(v, 0)) || same(nextafter(v, INFINITY))) return 1;
        }
    /* halves of a last digit: a value exactly between two 17-digit decimals where one exists */
    for (int k = 0; k < 200000; k++) {
        snprintf(t, sizeof t, "%llu5e%d", (unsigned long long)(rnd() % 10000000000000000ull), (int)(rnd() % 60) - 40);
        if (same(strtod(t, NULL))) return 1;
    }
    return 0;
}

/* the divisions by a constant as one product and a shift (numfmt.c div100, div1000 for x <
 * 2^58, div1e8 for x < 2^57, div1e8_small for y < 10^9), against C's division: every y, and
 * random x, x at a multiple of the divisor and one below it */
static int test_divisions(void) {
    for (uint32_t y = 0; y < 1000000000u; y++)
        if (div1e8_small(y) != y / 100000000u) {
            fprintf(stderr, "div1e8_small(%u) = %u\n", y, div1e8_small(y));
            return 1;
        }
    for (long k = 0; k < 20000000; k++) {
        uint64_t r = rnd(), x = r >> 6; /* < 2^58 */
        if (k % 3 == 1) x = x / 100000000u * 100000000u;
        if (k % 3 == 2) x = x / 100000000u * 100000000u - 1;
        if (k % 5 == 0) x = (1ull << 58) - 1 - (r & 0xffff);
        ENSURE(div100(x) == x / 100 && div1000(x) == x / 1000);
        ENSURE(div100(x / 1000 * 1000 - 1) == (x / 1000 * 1000 - 1) / 100);
        ENSURE(div1000(x / 1000 * 1000 - 1) == (x / 1000 * 1000 - 1) / 1000);
        x >>= 1; /* < 2^57 */
        ENSURE(div1e8(x) == x / 100000000u);
    }
    return 0;
}

static int test_coverage(void) {
    fprintf(stderr, "numfmt paths: %ld doubles compared, %ld through the fast path (k = 0: %ld, 1: %ld, 2: %ld, >= 3: %ld)\n",
            g_compared, g_fast, g_fast_k[0], g_fast_k[1], g_fast_k[2], g_fast_k[3]);
    ENSURE(g_compared > 30000000);
    ENSURE(g_fast > g_compared / 2);
    for (int k = 0; k < 4; k++) ENSURE(g_fast_k[k] > 10000);
    return 0;
}

TEST_MAIN(test_every_exponent, test_zeros_and_integers, test_decimals, test_coverage, test_divisions)
