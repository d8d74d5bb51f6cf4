/* Shortest round-trip double -> text (see numfmt.h for the method and the special values). */
#include "numfmt.h"

#include <pthread.h>
#include <stdint.h>
#include <string.h>
#if defined(__SSE2__) && !defined(NUMFMT_SCALAR)
#include <emmintrin.h>
#endif

__extension__ typedef unsigned __int128 u128;

/* powers 10^q for q in [Q_MIN, Q_MAX]: q = 16 - floor(log10 of the double's binary
 * magnitude), from 16 + 324 (the smallest subnormal, 2^-1074) down to 16 - 307 (2^1023) */
#define Q_MIN (-291)
#define Q_MAX 340
#define NPOW (Q_MAX - Q_MIN + 1)

/* fraction bits kept in the scaled values: X = v 10^q < 2^58, so X 2^F fits 128 bits */
#define F 56

/* 10^q ~= (pow_hi[i] * 2^64 + pow_lo[i]) * 2^pow_exp[i], i = q - Q_MIN, the 128-bit
 * significand normalised (top bit set) and rounded to nearest: relative error <= 2^-128 */
static uint64_t pow_hi[NPOW], pow_lo[NPOW];
static int pow_exp[NPOW];
static pthread_once_t pow_once = PTHREAD_ONCE_INIT;
static int pow_ready; /* set (release) once pow_once has run: the fast path skips the call */

static void pow_table_init(void);
/* the tables, made on first use (decompose_general checks, decompose's callers check once) */
static inline void ensure_tables(void) {
    if (!__atomic_load_n(&pow_ready, __ATOMIC_ACQUIRE)) {
        pthread_once(&pow_once, pow_table_init);
        __atomic_store_n(&pow_ready, 1, __ATOMIC_RELEASE);
    }
}

/* the same powers per biased binary exponent of a normal double (the fast path of
 * decompose): for bexp, q = 16 - floor(e2 log10 2) and the 128-bit power P of pow_hi/pow_lo
 * already shifted right by t - 64 (2..7 for every normal double), so that X 2^F = (4 m
 * P') >> 64 needs no variable shift; P' = P >> (t - 64) is exact for 0 <= q <= 51 (10^q has
 * at least 7 trailing zero bits at 128 bits); for q = 52..55, where P is still exact, and for
 * every other q the few 2^-64 lost are far below the shrink (no tie is possible there). general: 2 for bexp 0 and 0x7ff (subnormals, inf,
 * NaN), 1 where a boundary of an even significand can be an exact decimal integer (e - 2 +
 * q >= -1, see decompose_general): those take the general path */
typedef struct {
    uint64_t hi, lo; /* P' = hi 2^64 + lo: X 2^F = (4 m P') / 2^64 */
    int32_t q;       /* X = v 10^q */
    int32_t general; /* bit 1: always the general path; bit 0: when m is even */
    int64_t pad;     /* 32 bytes: the index is a shift */
} ExpPower;
static ExpPower exp_pow[2048];

/* ---- big integers for the table (little-endian 32-bit words) ---- */
#define BIG_WORDS 40 /* 1280 bits: 2^1200 and 10^340 (1130 bits) fit */
typedef struct {
    uint32_t w[BIG_WORDS];
} Big;

static int big_bits(const Big *b) {
    for (int i = BIG_WORDS - 1; i >= 0; i--)
        if (b->w[i]) return i * 32 + 32 - __builtin_clz(b->w[i]);
    return 0;
}

static int big_bit(const Big *b, int k) { return k >= 0 ? (int)(b->w[k / 32] >> (k % 32)) & 1 : 0; }

static void big_mul10(Big *b) {
    uint64_t carry = 0;
    for (int i = 0; i < BIG_WORDS; i++) {
        uint64_t x = (uint64_t)b->w[i] * 10u + carry;
        b->w[i] = (uint32_t)x;
        carry = x >> 32;
    }
}

static void big_div10(Big *b) {
    uint64_t rem = 0;
    for (int i = BIG_WORDS - 1; i >= 0; i--) {
        uint64_t x = (rem << 32) | b->w[i];
        b->w[i] = (uint32_t)(x / 10u);
        rem = x % 10u;
    }
}

/* the top 128 bits of b, rounded to nearest (a tie cannot occur: 10^q is not a dyadic
 * number with 129 significant bits, nor is 2^N / 10^n), as significand and the shift L - 128 */
static void big_top128(const Big *b, int index, int extra_exp) {
    int L = big_bits(b);
    u128 p = 0;
    for (int k = 0; k < 128; k++) p = (p << 1) | (u128)big_bit(b, L - 1 - k);
    int e = L - 128 + extra_exp;
    if (big_bit(b, L - 129)) {
        p++;
        if (p == 0) { /* carried out of 128 bits */
            p = (u128)1 << 127;
            e++;
        }
    }
    pow_hi[index] = (uint64_t)(p >> 64);
    pow_lo[index] = (uint64_t)p;
    pow_exp[index] = e;
}

static void pow_table_init(void) {
    Big b;
    memset(&b, 0, sizeof b);
    b.w[0] = 1;
    for (int q = 0; q <= Q_MAX; q++) { /* exact 10^q */
        big_top128(&b, q - Q_MIN, 0);
        big_mul10(&b);
    }
    /* 10^-n = 2^-1200 * (2^1200 / 10^n); floor(floor(x / 10) / 10) = floor(x / 100), and
     * 2^1200 / 10^291 still has 233 bits */
    memset(&b, 0, sizeof b);
    b.w[1200 / 32] = 1u << (1200 % 32);
    for (int n = 1; n <= -Q_MIN; n++) {
        big_div10(&b);
        big_top128(&b, -n - Q_MIN, -1200);
    }
    exp_pow[0].general = exp_pow[0x7ff].general = 2;
    for (int bexp = 1; bexp < 0x7ff; bexp++) {
        int e = bexp - 1075, e2 = bexp - 1023;
        int q = 16 - ((e2 * 315653) >> 20); /* as decompose_general */
        int i = q - Q_MIN;
        int t = -(e - 2 + pow_exp[i]) - F; /* 66..71 */
        u128 P = (((u128)pow_hi[i] << 64) | pow_lo[i]) >> (t - 64);
        exp_pow[bexp].hi = (uint64_t)(P >> 64);
        exp_pow[bexp].lo = (uint64_t)P;
        exp_pow[bexp].q = q;
        exp_pow[bexp].general = e - 2 + q >= -1;
    }
}


/* (M * P) >> t as 128 bits, P = hi * 2^64 + lo, 0 <= t < 128, the result known to fit; the
 * bits below 2^64 of M * lo are dropped when t >= 64 (an error below 2^-56 of a unit of X) */
static inline u128 mul_shift(uint64_t M, uint64_t hi, uint64_t lo, int t) {
    u128 b = (u128)M * hi;
    uint64_t a_hi = (uint64_t)(((u128)M * lo) >> 64);
    if (t >= 64) return (b + a_hi) >> (t - 64); /* every normal double: t is 66..71 */
    /* subnormals: the whole 192-bit product */
    u128 a = (u128)M * lo;
    uint64_t w0 = (uint64_t)a;
    u128 mid = (a >> 64) + (uint64_t)b;
    uint64_t w1 = (uint64_t)mid;
    uint64_t w2 = (uint64_t)(b >> 64) + (uint64_t)(mid >> 64);
    u128 low = ((u128)w1 << 64) | w0;
    if (t == 0) return low;
    return ((u128)w2 << (128 - t)) | (low >> t);
}

static const uint64_t pow10_u64[20] = {1ull,
                                       10ull,
                                       100ull,
                                       1000ull,
                                       10000ull,
                                       100000ull,
                                       1000000ull,
                                       10000000ull,
                                       100000000ull,
                                       1000000000ull,
                                       10000000000ull,
                                       100000000000ull,
                                       1000000000000ull,
                                       10000000000000ull,
                                       100000000000000ull,
                                       1000000000000000ull,
                                       10000000000000000ull,
                                       100000000000000000ull,
                                       1000000000000000000ull,
                                       10000000000000000000ull};

_Static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the digit writers make the digits of little-endian words");


/* the 16 ASCII digits of hi * 10^8 + lo (hi, lo < 10^8) as a 128-bit word, byte j = digit j.
 * With SSE2 (every x86-64) the lanes of digits8 (the other path, below), both halves at once:
 * x / 10^4 as (x * 0xd1b71759) >> 45 (exact for x < 10^8), y / 100 as ((y * 5243) >> 16) >> 3
 * for y < 10^4, z / 10 as (z * 6554) >> 16 for z < 100 (tests/test_numfmt.c writes every
 * lane value; test_numfmt_scalar runs the same test on the other path, NUMFMT_SCALAR) */
#if defined(__SSE2__) && !defined(NUMFMT_SCALAR)
typedef __m128i Digits; /* 16 ASCII digits, byte j = digit j */
static inline Digits digits16(uint32_t hi, uint32_t lo) {
    __m128i x = _mm_set_epi64x((long long)lo, (long long)hi);
    __m128i q = _mm_srli_epi64(_mm_mul_epu32(x, _mm_set1_epi32((int)0xd1b71759)), 45);
    __m128i r = _mm_sub_epi32(x, _mm_mul_epu32(q, _mm_set1_epi32(10000)));
    __m128i v = _mm_or_si128(q, _mm_slli_epi64(r, 32));        /* 32-bit lanes: the 4-digit halves */
    /* the multipliers of the two pmullw, hidden from GCC, which would otherwise make each of
     * them a chain of shifts and adds (7 instructions instead of 1) */
    __m128i c100 = _mm_set1_epi16(100), c2559 = _mm_set1_epi16(2559);
    __asm__("" : "+x"(c100), "+x"(c2559));
    __m128i t = _mm_srli_epi16(_mm_mulhi_epu16(v, _mm_set1_epi16(5243)), 3);
    __m128i u = _mm_sub_epi16(v, _mm_mullo_epi16(t, c100));
    __m128i w = _mm_or_si128(t, _mm_slli_epi32(u, 16));       /* 16-bit lanes: digit pairs */
    __m128i tens = _mm_mulhi_epu16(w, _mm_set1_epi16(6554));
    /* tens | ones << 8 as one product: 256 w - 2559 tens = 256 (w - 10 tens) + tens */
    __m128i pairs = _mm_sub_epi16(_mm_slli_epi16(w, 8), _mm_mullo_epi16(tens, c2559));
    return _mm_add_epi8(pairs, _mm_set1_epi8('0'));
}
static inline void store16(char *d, Digits x) { _mm_storeu_si128((__m128i *)(void *)d, x); }
/* x's bytes from byte s on (0 <= s < 16), zeros after: the 64-bit lanes shifted by counts in
 * registers (a count of 64 or more gives zero, as does a negative one, read as unsigned) */
static inline Digits digits_from(Digits x, int s) {
    __m128i high = _mm_unpackhi_epi64(x, _mm_setzero_si128());
    __m128i r = _mm_srl_epi64(x, _mm_cvtsi32_si128(8 * s));
    r = _mm_or_si128(r, _mm_sll_epi64(high, _mm_cvtsi32_si128(64 - 8 * s)));
    return _mm_or_si128(r, _mm_srl_epi64(high, _mm_cvtsi32_si128(8 * s - 64)));
}
#else
/* the 8 ASCII digits of x < 10^8, most significant first in memory order, as a 64-bit word
 * (little-endian), with no table and no divide instruction: the two 4-digit halves sit in the 32-bit
 * lanes of the word, each lane is split into y / 100 and y % 100 (16-bit lanes), each of
 * those into tens and ones (bytes). floor(y * 10486 / 2^20) = floor(y / 100) for every
 * y < 10^4 and floor(z * 103 / 2^10) = floor(z / 10) for every z < 100 (tests/test_numfmt.c
 * writes every such lane through numfmt_double); the lanes never carry into each other
 * (10^4 * 10486 < 2^32, 100 * 103 < 2^16) */
static inline uint64_t digits8(uint32_t x) {
    uint64_t halves = (uint64_t)(x / 10000) | ((uint64_t)(x % 10000) << 32);
    uint64_t hundreds = ((halves * 10486) >> 20) & 0x0000007f0000007full;
    uint64_t pairs = hundreds | ((halves - 100 * hundreds) << 16);
    uint64_t tens = ((pairs * 103) >> 10) & 0x000f000f000f000full;
    return (tens | ((pairs - 10 * tens) << 8)) | 0x3030303030303030ull;
}
typedef u128 Digits; /* 16 ASCII digits, byte j = digit j */
static inline Digits digits16(uint32_t hi, uint32_t lo) { return (u128)digits8(hi) | (u128)digits8(lo) << 64; }
static inline void store16(char *d, Digits x) { memcpy(d, &x, 16); }
static inline Digits digits_from(Digits x, int s) { return x >> (8 * s); } /* 0 <= s < 16 */
#endif

/* 1 if M 2^e2 10^q is an integer (exactly; M < 2^56): M 5^q 2^(e2 + q) needs enough
 * factors 2 (decided first: for a value below about 2^53 that alone says no), and for q < 0
 * the factor 5^-q */
static inline int exact_integer(uint64_t M, int e2, int q) {
    int twos = e2 + q;
    if (twos < 0 && (twos <= -64 || __builtin_ctzll(M) < -twos)) return 0;
    if (q >= 0) return 1;
    if (q < -24) return 0; /* 5^25 > 2^56 */
    for (int k = 0; k < -q; k++) {
        if (M % 5) return 0;
        M /= 5;
    }
    return 1;
}

/* where layout puts the parts of a positional text, by the exponent x of the first digit
 * (-5 <= x < 17, index x + 5). x < 0: "0.", -x - 1 zeros and the digits: the first digit at
 * 1 - x, the point and the shifted copy land past the text at 24 (harmless: the stores run to
 * p[40] anyway), length 1 - x + n. x >= 0: the digits from 0, the point after the x + 1 of the
 * integer part and the digits after it again (the tail from byte x on, x capped at 15: the 17th
 * digit is then the only one after a point), length n + 1, or x + 1 when n <= x + 1 (an
 * integer: no point). The text's length is n + len_add if n > len_min, else len_min. A table, not arithmetic on x: the choices
 * between the two forms cost more instructions than the loads */
typedef struct {
    int8_t at, dot, shift, len_add, len_min;
} PositionalLayout;
#define POS_NEG(x) {(int8_t)(1 - (x)), 24, 0, (int8_t)(1 - (x)), -1}
#define POS(x) {0, (int8_t)((x) + 1), (int8_t)((x) < 15 ? (x) : 15), 1, (int8_t)((x) + 1)}
static const PositionalLayout positional[22] = {POS_NEG(-5), POS_NEG(-4), POS_NEG(-3), POS_NEG(-2), POS_NEG(-1),
                                                POS(0),      POS(1),      POS(2),      POS(3),      POS(4),
                                                POS(5),      POS(6),      POS(7),      POS(8),      POS(9),
                                                POS(10),     POS(11),     POS(12),     POS(13),     POS(14),
                                                POS(15),     POS(16)};

/* x / 100 and x / 1000 for x < 2^58 (X is below 2 10^17), one product and one shift each:
 * floor(x ceil(2^70 / 100) / 2^70) = floor(x / 100) as the excess, x 99 / (100 2^70), is
 * below 2^-12 < 1 / 100 (likewise 2^73 / 1000); C's / has to allow every 64-bit x, which
 * needs a shift more */
static inline uint64_t div100(uint64_t x) { return (uint64_t)(((u128)x * 11805916207174113035ull) >> 64) >> 6; }
static inline uint64_t div1000(uint64_t x) { return (uint64_t)(((u128)x * 9444732965739290428ull) >> 64) >> 9; }
/* x / 10^8 for x < 2^57, y / 10^8 for y < 10^9, one product each: floor(x ceil(2^90 /
 * 10^8) / 2^90) (the excess is below x / 2^90 < 2^-33), and floor(y 1441151881 / 2^57)
 * (1441151881 = ceil(2^57 / 10^8), the excess below 10^9 0.25 / 2^57 < 10^-8);
 * tests/test_numfmt_paths.c checks every y and these four at the edges of their ranges */
static inline uint64_t div1e8(uint64_t x) { return (uint64_t)(((u128)x * 12379400392853802749ull) >> 64) >> 26; }
static inline uint32_t div1e8_small(uint32_t y) { return (uint32_t)(((uint64_t)y * 1441151881u) >> 57); }

/* the text of the decimal c 10^(x - n + 1) (c has n <= 17 digits, its first of exponent x)
 * at p; returns the end. Positional for -5 <= x < 17 ("0.00012", "12.5", "1200"), else
 * scientific ("1.25e-07", "6e+23"). The digits are made in registers and stored with
 * fixed-size stores that overlap and are never read back (no store-to-load forwarding
 * stall), and the positional layouts take no data-dependent branch; the stores run past the
 * text up to p[40] (p is out or out + 1: NUMFMT_MAX); the text itself is at most 24 bytes */
__attribute__((always_inline)) static inline char *layout(uint64_t c, int n, int x, char *p) {
    /* the 17 digits of c 10^(17 - n): the first, and the other 16 as a 128-bit word whose
     * byte j is digit j + 1 */
    uint64_t c17 = c * pow10_u64[17 - n];
    /* c17 < 10^17 split at 10^8, and its upper 9 digits again */
    uint64_t hi9 = div1e8(c17);
    uint32_t lo8 = (uint32_t)(c17 - hi9 * 100000000u);
    uint32_t lead = div1e8_small((uint32_t)hi9), hi8 = (uint32_t)hi9 - lead * 100000000u;
    char first = (char)('0' + lead);
    Digits tail = digits16(hi8, lo8);
    if (__builtin_expect(x >= -5 && x < 17, 1)) {
        /* x < 0: "0.", -x - 1 zeros, the digits. x >= 0: the digits, then the point after
         * the x + 1 of the integer part and the digits after it again (for x < 0 these two
         * stores land past the end, at p + 24) */
        const PositionalLayout *L = &positional[x + 5];
        memcpy(p, "0.000000", 8);
        p[L->at] = first;
        store16(p + L->at + 1, tail);
        p[L->dot] = '.';
        store16(p + L->dot + 1, digits_from(tail, L->shift));
        int len = n > L->len_min ? n + L->len_add : L->len_min;
        return p + len;
    }
    p[0] = first;
    p[1] = '.';
    store16(p + 2, tail);
    p += n > 1 ? n + 1 : 1;
    *p++ = 'e';
    *p++ = x < 0 ? '-' : '+';
    int ax = x < 0 ? -x : x;
    if (ax >= 100) {
        *p++ = (char)('0' + ax / 100);
        ax %= 100;
    }
    *p++ = (char)('0' + ax / 10);
    *p++ = (char)('0' + ax % 10);
    return p;
}

/* a double as a decimal: v = (-1)^neg c 10^(x - n + 1), c of n digits (the first of exponent
 * x); n = 0 for zero (c = 0) and for kind 1 = infinity, 2 = NaN (c, x unused): the text
 * writer's one test for the rare forms */
typedef struct {
    uint64_t c;
    int16_t n, x;
    uint8_t neg, kind;
} Decimal;

/* the shortest decimal of v (numfmt.h): every double (decompose, below, takes a shorter way
 * for most, with the same result) */
__attribute__((noinline)) static void decompose_general(double v, Decimal *d) {
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    d->neg = (uint8_t)(bits >> 63);
    d->kind = 0;
    /* integers |v| < 2^53, zero included (-0 is "-0"): the neighbours are at most 1 away, so
     * the rounding interval holds no other integer and no shorter decimal; the digits of the
     * integer are the shortest text */
    if (__builtin_fabs(v) < 0x1p53) {
        int64_t iv = (int64_t)v;
        if ((double)iv == v) {
            uint64_t a = (uint64_t)(iv < 0 ? -iv : iv);
            /* its digits: t = floor(log10(2) * bits) is the count or one more (1233 / 2^12 ~
             * log10 2); zero gets 0 (Decimal) */
            int t = ((64 - __builtin_clzll(a | 1)) * 1233) >> 12;
            int n = t + (a >= pow10_u64[t]);
            d->c = a;
            d->n = (int16_t)n;
            d->x = (int16_t)(n - 1);
            return;
        }
    }
    uint64_t frac = bits & ((1ull << 52) - 1);
    int bexp = (int)((bits >> 52) & 0x7ff);
    if (__builtin_expect(bexp == 0x7ff, 0)) {
        d->kind = frac ? 2 : 1;
        d->n = 0;
        return;
    }
    ensure_tables();
    uint64_t m;
    int e;
    if (bexp) {
        m = frac | (1ull << 52);
        e = bexp - 1075;
    } else {
        m = frac;
        e = -1074;
    }
    /* v = m 2^e; its neighbours are (m +- 1) 2^e, but below a power of two the lower one is
     * half as far (except at the smallest normal exponent) */
    int lower_closer = frac == 0 && bexp > 1;
    int e2 = bexp ? bexp - 1023 : e + 63 - __builtin_clzll(m); /* 2^e2 <= v < 2^(e2+1) */
    /* floor(e2 log10 2): exact for |e2| <= 2620 (checked for every e2 of a double against
     * the real-number floor by tests/test_numfmt.c through the round trip at every exponent);
     * >> of a negative int is arithmetic with GCC and Clang */
    int e10 = (e2 * 315653) >> 20;
    int q = 16 - e10; /* X = v 10^q is in [10^16, 2 10^17) */
    int i = q - Q_MIN;
    uint64_t hi = pow_hi[i], lo = pow_lo[i];
    /* M 2^(e-2) * P 2^B = (M P) 2^-s; keep F bits of fraction: t = s - F */
    int t = -(e - 2 + pow_exp[i]) - F;
    uint64_t mv = 4 * m, mu = 4 * m + 2, ml = lower_closer ? 4 * m - 1 : 4 * m - 2;
    const u128 one = (u128)1 << F, shrink = (u128)1 << (F - 32);
    /* X = mv P 2^-t; the boundaries are X + 2 P 2^-t and X - 2 (or 1) P 2^-t: P 2^-t by a
     * shift, not two more products. Each computed value is within 5.25 units of 2^-F of the
     * exact one, far less than the shrink; U is never above its exact value, L never below */
    u128 X = mul_shift(mv, hi, lo, t);
    uint64_t vi = (uint64_t)(X >> F), vf = (uint64_t)X & (((uint64_t)1 << F) - 1);
    uint64_t up, low;
    if (__builtin_expect(bexp != 0, 1)) {
        /* a normal double (t is 66..71): P 2^-t < 2^60 (it is X / mv, mv >= 2^54), so the
         * boundaries are vi plus 64-bit offsets from X's fraction */
        uint64_t D = hi >> (t - 64);
        up = vi + ((vf + 2 * D - (uint64_t)shrink) >> F);
        int64_t lf = (int64_t)(vf + (uint64_t)shrink) - (int64_t)(lower_closer ? D : 2 * D);
        low = vi + (uint64_t)((lf + (int64_t)one - 1) >> F); /* ceil; >> of a negative int64
                                                               * is arithmetic (GCC, Clang) */
    } else {
        u128 D = (((u128)hi << 64) | lo) >> t; /* P 2^-t, t < 128 */
        up = (uint64_t)((X + 2 * D - shrink) >> F);
        low = (uint64_t)((X - (lower_closer ? D : 2 * D) + shrink + one - 1) >> F);
    }
    /* strtod rounds a tie to the even significand: for an even m, a boundary that is exactly
     * a decimal integer here belongs to the interval (the computed value is within 2^-55 of
     * it, so rounding finds that integer). mu and ml have at most one factor 2, so neither
     * is exact unless e - 2 + q >= -1 (exact_integer's first test), which for q >= 0 means
     * v >= 2^53 roughly: a branch that is all but never taken */
    if (__builtin_expect(!(m & 1) && e - 2 + q >= -1, 0)) {
        u128 D = (((u128)hi << 64) | lo) >> t;
        if (exact_integer(mu, e - 2, q)) up = (uint64_t)((X + 2 * D + one / 2) >> F);
        if (exact_integer(ml, e - 2, q)) low = (uint64_t)((X - (lower_closer ? D : 2 * D) + one / 2) >> F);
    }
    /* the shortest: the largest k for which a multiple of 10^k lies in [low, up] (if one of
     * 10^(k+1) does, so does one of 10^k), which is when up's remainder by 10^k is at most
     * up - low (the interval holds at least one integer: it is at least 2^-53 X wide). k is
     * 0, 1 or 2 for all but the short decimals: those three are decided without a branch,
     * the rest by a loop from k = 3 */
    uint64_t width = up - low;
    uint64_t up1 = up / 10, up2 = up / 100, up3 = up / 1000;
    int k;
    uint64_t c, rem;
    if (__builtin_expect(up - up3 * 1000 <= width, 0)) {
        k = 3;
        while (k < 19 && up % pow10_u64[k + 1] <= width) k++;
        c = vi / pow10_u64[k];
        rem = vi - c * pow10_u64[k];
        uint64_t tk = pow10_u64[k];
        if (2 * rem > tk || (2 * rem == tk && (vf || (c & 1)))) c++;
    } else {
        int ok1 = up - up1 * 10 <= width, ok2 = up - up2 * 100 <= width;
        k = ok1 + ok2; /* ok2 implies ok1 */
        const uint64_t cs[3] = {vi, vi / 10, vi / 100};
        c = cs[k];
        rem = vi - c * pow10_u64[k];
        /* the nearest to X: the part of X below c 10^k in units of 2^-F (rem < 100) against
         * half of 10^k, a tie to the even c */
        uint64_t below = (rem << F) | vf, half = pow10_u64[k] << (F - 1);
        c += (below > half) | ((below == half) & c);
    }
    /* the nearest multiple may lie just outside [low, up]: then the next one inward is in it
     * (one is, and it is at most one step from the nearest). Below low it happens at a power
     * of two, where the interval's lower part is half as wide (tests/test_numfmt.c fails
     * without the step); above up, for an interval that is otherwise symmetric about X, only
     * where X is half a step from both: kept for that */
    uint64_t ck = c * pow10_u64[k];
    c += (ck < low) - (ck > up);
    /* c ~ X / 10^k has as many digits as X less k, or one more (rounded up to a power of
     * ten); it has no trailing zero (c 10^k would be a multiple of 10^(k+1) in [low, up]), and
     * at most 17 digits (the interval is wider than 10 units when X >= 10^17) */
    int n = 17 + (vi >= pow10_u64[17]) - k; /* vi >= 10^16: c >= 10^(n-1), n >= 1 */
    n += c >= pow10_u64[n];
    d->c = c;
    d->n = (int16_t)n;
    d->x = (int16_t)(k - q + n - 1);
}

/* the shortest decimal of v: decompose_general's, computed the same way, for the doubles
 * that are most of a row: integers below 2^53 (zero included) as there, and normal doubles
 * that are not a power of two and not an even significand whose boundaries could be exact
 * decimals (exp_pow's general flag), through exp_pow and with the common lengths decided
 * without a branch; every other double goes to decompose_general (tests/test_numfmt_paths.c
 * checks the two against each other at every exponent). The caller has run ensure_tables */
__attribute__((always_inline)) static inline void decompose(double v, Decimal *d) {
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    d->neg = (uint8_t)(bits >> 63);
    d->kind = 0;
    if ((bits << 1) == 0) { /* +-0, as decompose_general makes it */
        d->c = 0;
        d->n = 0;
        d->x = -1;
        return;
    }
    /* integers 1 <= |a| < 2^53, as decompose_general (below 1 only zero is one: the
     * conversions are left out for the many numbers of a row below 1) */
    if ((uint32_t)((bits >> 52) & 0x7ff) - 1023u < 53u) {
        int64_t iv = (int64_t)v;
        if ((double)iv == v) {
            uint64_t a = (uint64_t)(iv < 0 ? -iv : iv);
            int t = ((64 - __builtin_clzll(a)) * 1233) >> 12;
            int n = t + (a >= pow10_u64[t]);
            d->c = a;
            d->n = (int16_t)n;
            d->x = (int16_t)(n - 1);
            return;
        }
    }
    uint64_t frac = bits & ((1ull << 52) - 1);
    const ExpPower *ep = &exp_pow[(bits >> 52) & 0x7ff];
    if (__builtin_expect(frac == 0 || (ep->general & (2 | (int32_t)(~frac & 1))), 0)) {
        decompose_general(v, d);
        return;
    }
    /* X 2^F = mv P 2^-t with mv = 4 m, as decompose_general's, from one 64x128 product;
     * D = P 2^-t (in units of 2^-F of X per unit of mv) is ep->hi, and the interval is
     * X +- 2 D, shrunk */
    const uint64_t one = 1ull << F, shrink = 1ull << (F - 32);
    uint64_t mv = (frac | (1ull << 52)) << 2;
    u128 b = (u128)mv * ep->hi;
    uint64_t a = (uint64_t)(((u128)mv * ep->lo) >> 64);
    uint64_t x_lo = (uint64_t)b + a, x_hi = (uint64_t)(b >> 64) + (x_lo < a); /* X 2^F */
    uint64_t vi = x_hi << (64 - F) | x_lo >> F, vf = x_lo & (one - 1);
    uint64_t D2 = 2 * ep->hi;
    uint64_t up = vi + ((vf + D2 - shrink) >> F);
    uint64_t low = vi + (uint64_t)(((int64_t)(vf + shrink) - (int64_t)D2 + (int64_t)(one - 1)) >> F);
    /* the shortest, as decompose_general: k = 0, 1, 2 without a branch, k >= 3 in a loop */
    uint64_t width = up - low;
    uint64_t up3 = div1000(up);
    int k, n, x;
    uint64_t c;
    if (__builtin_expect(up - up3 * 1000 <= width, 0)) {
        k = 3;
        while (k < 19 && up % pow10_u64[k + 1] <= width) k++;
        c = vi / pow10_u64[k];
        uint64_t rem = vi - c * pow10_u64[k], tk = pow10_u64[k];
        if (2 * rem > tk || (2 * rem == tk && (vf || (c & 1)))) c++;
        /* c may be 10^n here, for n = 0: X's nearest power of ten itself (0.99999999999999991e-307
         * is "1e-307"; tests/test_numfmt_paths.c) */
        n = 17 + (vi >= pow10_u64[17]) - k;
        n += c >= pow10_u64[n];
        x = k - ep->q + n - 1;
    } else {
        uint64_t up1 = up / 10, up2 = div100(up);
        int ok1 = up - up1 * 10 <= width, ok2 = up - up2 * 100 <= width;
        k = ok1 + ok2; /* ok2 implies ok1 */
        uint64_t v1 = vi / 10, v2 = div100(vi);
        const uint64_t cs[3] = {vi, v1, v2}; /* fewer instructions than a pick of picks */
        c = cs[k];
        uint64_t rem = vi - c * pow10_u64[k];
        uint64_t below = (rem << F) | vf, half = pow10_u64[k] << (F - 1);
        c += (below > half) | ((below == half) & c);
        int big = vi >= pow10_u64[17];
        n = 17 + big - k;
        x = 16 + big - ep->q; /* k - q + n - 1 */
    }
    /* unlike decompose_general's, this interval is symmetric about X (low = ceil(X - h), up =
     * floor(X + h), the same h): the multiple of 10^k nearest to X is at most as far from X
     * as the one in the interval, so it is in the interval too (an integer within h of X),
     * and no step inward is needed. Nor is c rounded up to 10^n for k <= 2 (n >= 15): c 10^k
     * would be a multiple of 10^(k+1) in the interval, and k is the largest with one. So c
     * has exactly n digits there (vi >= 10^16) */
    d->c = c;
    d->n = (int16_t)n;
    d->x = (int16_t)x;
}

/* the text of d at out (NUMFMT_MAX bytes, not NUL-terminated); returns its end */
__attribute__((always_inline)) static inline char *write_text(const Decimal *d, char *p) {
    /* the sign without a branch: '-' is stored always, kept for a negative v */
    *p = '-';
    if (__builtin_expect(d->n == 0, 0)) {
        if (d->kind == 0) { /* zero: often a whole column (a silent muscle's force, activation...) */
            p += d->neg;
            *p = '0';
            return p + 1;
        }
        p += d->kind == 1 && d->neg;
        memcpy(p, d->kind == 2 ? "nan" : "inf", 4); /* NaN: no sign */
        return p + 3;
    }
    return layout(d->c, d->n, d->x, p + d->neg);
}

int numfmt_double(double v, char *out) {
    Decimal d;
    ensure_tables();
    decompose(v, &d);
    char *end = write_text(&d, out);
    *end = '\0';
    return (int)(end - out);
}

size_t numfmt_row(const double *values, int n, char *line) {
    /* in blocks: first every number's decimal, then every text. The decimals of a block are
     * independent of each other, so the processor works on several at once; one after the
     * other (each text's place depends on the one before) each number's long chain of
     * dependent multiplications would run alone */
    enum { BLOCK = 16 };
    Decimal d[BLOCK];
    char *p = line;
    ensure_tables();
    for (int b = 0; b < n; b += BLOCK) {
        int m = n - b < BLOCK ? n - b : BLOCK;
        for (int k = 0; k < m; k++) decompose(values[b + k], &d[k]);
        for (int k = 0; k < m; k++) {
            p = write_text(&d[k], p);
            *p++ = ',';
        }
    }
    if (n) p[-1] = '\n';
    else *p++ = '\n';
    return (size_t)(p - line);
}
