/* Shortest round-trip text for doubles (the CSV writer's number format).
 *
 * numfmt_double writes the shortest decimal that strtod reads back as the same double, bit
 * for bit (the nearest of the shortest when several exist), in a form strtod, Python and
 * spreadsheet programs read: "0.001", "-12.5", "1.2345678901234567e-07", "6e+23".
 *
 * Special values (the policy): -0.0 is written "-0" and reads back as -0.0; +-infinity as
 * "inf" / "-inf"; every NaN as "nan" (NaN-ness round-trips, its sign and payload do not:
 * strtod("nan") is the quiet positive NaN).
 *
 * Why this code is ours: Debian ships no shortest-double formatter usable from C (the Ryu
 * package is Rust source; double-conversion, libfmt (Dragonbox inside) and libdragonbox-dev are
 * C++), and glibc's printf("%.17g") is the 100 ns-per-number path this replaces. Measured on
 * the rows of a real run (bench/results.md, "Output rows, second pass"): Dragonbox's digits,
 * through libfmt 9's exported dragonbox::to_decimal<double> and this file's text, cost the
 * same as ours did then (and give the same text for every number); double-conversion's
 * ToShortest costs 2.4x. The third pass ("Output rows, third pass") made ours 1.6x faster.
 *
 * The method: the double's rounding interval is scaled by a 128-bit power of ten (a table
 * computed exactly with big integers on first use) to X = v 10^q in [10^16, 2 10^17), its ends
 * X +- P 2^-t from one product and one shift, shrunk by 2^-32 of a unit of the 17th digit (far
 * more than the few 2^-56 of error of the scaled values), and the shortest decimal inside it
 * is taken, the nearest to X of them; a decimal strictly inside the exact interval always
 * reads back as the double (tests/test_numfmt.c checks millions against strtod and against
 * printf's correctly rounded digits). For speed: integers below 2^53 (zero included) take
 * their own path; the other normal doubles but powers of two (and even significands whose
 * interval ends could be exact decimals, above about 2^53) take a fast path with the power
 * table kept per binary exponent, pre-shifted (one 64x128 product, no variable shift), and a
 * symmetric interval (no step back into it), checked against the general path by
 * tests/test_numfmt_paths.c; the common lengths (the last 0, 1 or 2 digits dropped) are
 * decided by arithmetic, not by branches that mispredict on mixed data; divisions by
 * constants take one product each for the ranges they see; the digits are made in registers
 * (no table; 16 at once with SSE2, which every x86-64 has, else 8 at a time in a 64-bit word)
 * and stored with fixed-size overlapping stores, never read back; a positional text's
 * layout comes from a table by its exponent. Thread-safe. */
#ifndef ELBOW_NUMFMT_H
#define ELBOW_NUMFMT_H

#include <stddef.h>

/* the bytes numfmt_double may write at out: its text is at most 25 with the NUL
 * ("-2.2250738585072014e-308"), but its fixed-size stores reach out[41] */
#define NUMFMT_MAX 48

/* writes v into out (NUMFMT_MAX bytes, NUL-terminated) and returns the length */
int numfmt_double(double v, char *out);

/* one CSV row: the texts of values[0..n) (numfmt_double's), ',' between, '\n' at the end,
 * into line (n * NUMFMT_MAX + 1 bytes); returns the length (not NUL-terminated) */
size_t numfmt_row(const double *values, int n, char *line);

#endif
