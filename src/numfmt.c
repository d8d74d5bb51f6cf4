/* Shortest round-trip double -> text (see numfmt.h for the method and the special values). */
#include "numfmt.h"

#include <pthread.h>
#include <stdint.h>
#include <string.h>

__extension__ typedef unsigned __int128 u128;

/* powers 10^q for q in [Q_MIN, Q_MAX]: q = 16 - floor(log10 of the double's binary
 * magnitude), from 16 + 324 (the smallest subnormal, 2^-1074) down to 16 - 307 (2^1023) */
#define Q_MIN (-291)
#define Q_MAX 340
#define NPOW (Q_MAX - Q_MIN + 1)

/* 10^q ~= (pow_hi[i] * 2^64 + pow_lo[i]) * 2^pow_exp[i], i = q - Q_MIN, the 128-bit
 * significand normalised (top bit set) and rounded to nearest: relative error <= 2^-128 */
static uint64_t pow_hi[NPOW], pow_lo[NPOW];
static int pow_exp[NPOW];
static pthread_once_t pow_once = PTHREAD_ONCE_INIT;
static int pow_ready; /* set (release) once pow_once has run: the fast path skips the call */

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
}

/* fraction bits kept in the scaled values: X = v 10^q < 2^58, so X 2^F fits 128 bits */
#define F 56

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

static const char digit_pairs[201] = "00010203040506070809101112131415161718192021222324252627282930313233343536373839"
                                     "40414243444546474849505152535455565758596061626364656667686970717273747576777879"
                                     "8081828384858687888990919293949596979899";

/* exactly 8 digits of x < 10^8 at d */
static inline void write8(uint32_t x, char *d) {
    uint32_t hi = x / 10000, lo = x % 10000;
    memcpy(d, digit_pairs + 2 * (hi / 100), 2);
    memcpy(d + 2, digit_pairs + 2 * (hi % 100), 2);
    memcpy(d + 4, digit_pairs + 2 * (lo / 100), 2);
    memcpy(d + 6, digit_pairs + 2 * (lo % 100), 2);
}

/* the n decimal digits of c (0 < c < 10^n <= 10^24) at d */
static inline void write_digits(uint64_t c, int n, char *d) {
    char tmp[24];
    /* three fixed 8-digit groups, then the last n of them */
    write8((uint32_t)(c % 100000000u), tmp + 16);
    c /= 100000000u;
    if (n > 8) {
        write8((uint32_t)(c % 100000000u), tmp + 8);
        c /= 100000000u;
        if (n > 16) write8((uint32_t)c, tmp);
    }
    memcpy(d, tmp + 24 - n, (size_t)n);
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

/* 1 if M 2^e2 10^q is an integer (exactly; M < 2^56) */
static int exact_integer(uint64_t M, int e2, int q) {
    if (q < 0) { /* needs 5^-q to divide M */
        if (q < -24) return 0; /* 5^25 > 2^56 */
        for (int k = 0; k < -q; k++) {
            if (M % 5) return 0;
            M /= 5;
        }
    }
    int twos = e2 + q;
    return twos >= 0 || (twos > -64 && __builtin_ctzll(M) >= -twos);
}

int numfmt_double(double v, char *out) {
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    char *p = out;
    if (bits >> 63) *p++ = '-';
    uint64_t frac = bits & ((1ull << 52) - 1);
    int bexp = (int)((bits >> 52) & 0x7ff);
    if (bexp == 0x7ff) {
        if (frac) p = out; /* NaN: no sign */
        memcpy(p, frac ? "nan" : "inf", 4);
        return (int)(p - out) + 3;
    }
    if (bexp == 0 && frac == 0) {
        memcpy(p, "0", 2);
        return (int)(p - out) + 1;
    }
    if (!__atomic_load_n(&pow_ready, __ATOMIC_ACQUIRE)) {
        pthread_once(&pow_once, pow_table_init);
        __atomic_store_n(&pow_ready, 1, __ATOMIC_RELEASE);
    }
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
    int e2 = e + 63 - __builtin_clzll(m);                     /* 2^e2 <= v < 2^(e2+1) */
    /* floor(e2 log10 2): exact for |e2| <= 2620 (checked for every e2 of a double against
     * the real-number floor by tests/test_numfmt.c through the round trip at every exponent);
     * >> of a negative int is arithmetic with GCC and Clang */
    int e10 = (e2 * 315653) >> 20;
    int q = 16 - e10;                                         /* X = v 10^q is in [10^16, 2 10^17) */
    int i = q - Q_MIN;
    uint64_t hi = pow_hi[i], lo = pow_lo[i];
    /* M 2^(e-2) * P 2^B = (M P) 2^-s; keep F bits of fraction: t = s - F */
    int t = -(e - 2 + pow_exp[i]) - F;
    uint64_t mv = 4 * m, mu = 4 * m + 2, ml = lower_closer ? 4 * m - 1 : 4 * m - 2;
    const u128 one = (u128)1 << F, shrink = (u128)1 << (F - 32);
    u128 X = mul_shift(mv, hi, lo, t);
    u128 U = mul_shift(mu, hi, lo, t) - shrink; /* shrunk: strictly inside */
    u128 L = mul_shift(ml, hi, lo, t) + shrink;
    uint64_t up = (uint64_t)(U >> F);
    uint64_t low = (uint64_t)((L + one - 1) >> F); /* ceil */
    /* strtod rounds a tie to the even significand: for an even m, a boundary that is exactly
     * a decimal integer here belongs to the interval (the computed value is within 2^-55 of
     * it, so rounding finds that integer) */
    if (!(m & 1)) {
        if (exact_integer(mu, e - 2, q)) up = (uint64_t)((U + shrink + one / 2) >> F);
        if (exact_integer(ml, e - 2, q)) low = (uint64_t)((L - shrink + one / 2) >> F);
    }
    uint64_t vi = (uint64_t)(X >> F), vf = (uint64_t)X & (((uint64_t)1 << F) - 1);
    /* the shortest: drop digits while a multiple of 10^k stays in [low, up] */
    int k = 0;
    for (;;) {
        uint64_t l2 = (low + 9) / 10, u2 = up / 10;
        if (l2 > u2) break;
        low = l2;
        up = u2;
        k++;
    }
    /* the nearest to X among them */
    uint64_t c, tk = pow10_u64[k];
    if (k == 0) {
        const uint64_t half = (uint64_t)1 << (F - 1);
        c = vi + (vf > half || (vf == half && (vi & 1)));
    } else {
        c = vi / tk;
        uint64_t rem = vi - c * tk;
        if (2 * rem > tk || (2 * rem == tk && (vf || (c & 1)))) c++;
    }
    if (c < low) c = low;
    if (c > up) c = up;
    /* c ~ X / 10^k has as many digits as X less k, or one more (rounded up to a power of ten) */
    int n = 17 + (vi >= pow10_u64[17]) - k;
    if (n < 1) n = 1;
    if (c >= pow10_u64[n]) n++;
    else if (n > 1 && c < pow10_u64[n - 1]) n--;
    while (c % 10 == 0) {
        c /= 10;
        k++;
        n--;
    }
    char d[24];
    write_digits(c, n, d);
    int x = k - q + n - 1; /* the exponent of the leading digit */
    if (x >= -5 && x < 17) {
        if (x >= n - 1) { /* an integer */
            memcpy(p, d, (size_t)n);
            p += n;
            for (int z = 0; z < x - (n - 1); z++) *p++ = '0';
        } else if (x >= 0) {
            memcpy(p, d, (size_t)x + 1);
            p += x + 1;
            *p++ = '.';
            memcpy(p, d + x + 1, (size_t)(n - x - 1));
            p += n - x - 1;
        } else {
            *p++ = '0';
            *p++ = '.';
            for (int z = 0; z < -x - 1; z++) *p++ = '0';
            memcpy(p, d, (size_t)n);
            p += n;
        }
    } else {
        *p++ = d[0];
        if (n > 1) {
            *p++ = '.';
            memcpy(p, d + 1, (size_t)n - 1);
            p += n - 1;
        }
        *p++ = 'e';
        *p++ = x < 0 ? '-' : '+';
        int ax = x < 0 ? -x : x;
        if (ax >= 100) {
            *p++ = (char)('0' + ax / 100);
            ax %= 100;
        }
        memcpy(p, digit_pairs + 2 * ax, 2);
        p += 2;
    }
    *p = '\0';
    return (int)(p - out);
}
