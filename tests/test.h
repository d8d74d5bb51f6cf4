/* Minimal C test harness, after Box2D's test/test_macros.h.
 *
 * Each tests/test_<suite>.c is its own executable registered with CTest:
 *
 *   static int test_isometric_steady_state(void) {
 *       ENSURE_NEAR(t_ss, 5.86, 1e-2);
 *       return 0;
 *   }
 *   TEST_MAIN(test_isometric_steady_state, test_time_constant)
 *
 * An optional argv[1] runs only the tests whose name contains it. A failing
 * ENSURE prints file:line and the values, and fails the test (return 1).
 */
#ifndef ELBOW_TEST_H
#define ELBOW_TEST_H

#include <math.h>
#include <stdio.h>
#include <string.h>

#define ENSURE(cond)                                                                   \
    do {                                                                               \
        if (!(cond)) {                                                                 \
            fprintf(stderr, "%s:%d: ENSURE(%s) failed\n", __FILE__, __LINE__, #cond);  \
            return 1;                                                                  \
        }                                                                              \
    } while (0)

/* |a - b| <= tol, with both values printed on failure; NaN always fails */
#define ENSURE_NEAR(a, b, tol)                                                         \
    do {                                                                               \
        double ensure_a_ = (double)(a), ensure_b_ = (double)(b), ensure_t_ = (tol);    \
        if (!(fabs(ensure_a_ - ensure_b_) <= ensure_t_)) {                             \
            fprintf(stderr, "%s:%d: ENSURE_NEAR(%s, %s, %g): %.12g vs %.12g (diff %.3g)\n", \
                    __FILE__, __LINE__, #a, #b, ensure_t_, ensure_a_, ensure_b_,         \
                    fabs(ensure_a_ - ensure_b_));                                      \
            return 1;                                                                  \
        }                                                                              \
    } while (0)

/* |a - b| <= rel * |b| */
#define ENSURE_REL(a, b, rel)                                                          \
    do {                                                                               \
        double ensure_a_ = (double)(a), ensure_b_ = (double)(b), ensure_r_ = (rel);    \
        if (!(fabs(ensure_a_ - ensure_b_) <= ensure_r_ * fabs(ensure_b_))) {            \
            fprintf(stderr, "%s:%d: ENSURE_REL(%s, %s, %g): %.12g vs %.12g (rel %.3g)\n", \
                    __FILE__, __LINE__, #a, #b, ensure_r_, ensure_a_, ensure_b_,         \
                    fabs(ensure_a_ - ensure_b_) / fabs(ensure_b_));                    \
            return 1;                                                                  \
        }                                                                              \
    } while (0)

typedef int (*TestFn)(void);
typedef struct {
    const char *name;
    TestFn fn;
} TestCase;

static inline int test_run_all(const TestCase *cases, int ncases, int argc, char **argv) {
    const char *filter = argc > 1 ? argv[1] : NULL;
    int failed = 0, ran = 0;
    for (int i = 0; i < ncases; i++) {
        if (filter && !strstr(cases[i].name, filter)) continue;
        ran++;
        int rc = cases[i].fn();
        printf("%s %s\n", rc ? "FAIL" : "ok  ", cases[i].name);
        fflush(stdout);
        if (rc) failed++;
    }
    printf("%d/%d passed\n", ran - failed, ran);
    return (failed || ran == 0) ? 1 : 0;
}

#define TEST_ENTRY_(fn) {#fn, fn},
#define TEST_MAP1_(m, x) m(x)
/* expand up to 40 test names */
#define TEST_FE_1(m, x) m(x)
#define TEST_FE_2(m, x, ...) m(x) TEST_FE_1(m, __VA_ARGS__)
#define TEST_FE_3(m, x, ...) m(x) TEST_FE_2(m, __VA_ARGS__)
#define TEST_FE_4(m, x, ...) m(x) TEST_FE_3(m, __VA_ARGS__)
#define TEST_FE_5(m, x, ...) m(x) TEST_FE_4(m, __VA_ARGS__)
#define TEST_FE_6(m, x, ...) m(x) TEST_FE_5(m, __VA_ARGS__)
#define TEST_FE_7(m, x, ...) m(x) TEST_FE_6(m, __VA_ARGS__)
#define TEST_FE_8(m, x, ...) m(x) TEST_FE_7(m, __VA_ARGS__)
#define TEST_FE_9(m, x, ...) m(x) TEST_FE_8(m, __VA_ARGS__)
#define TEST_FE_10(m, x, ...) m(x) TEST_FE_9(m, __VA_ARGS__)
#define TEST_FE_11(m, x, ...) m(x) TEST_FE_10(m, __VA_ARGS__)
#define TEST_FE_12(m, x, ...) m(x) TEST_FE_11(m, __VA_ARGS__)
#define TEST_FE_13(m, x, ...) m(x) TEST_FE_12(m, __VA_ARGS__)
#define TEST_FE_14(m, x, ...) m(x) TEST_FE_13(m, __VA_ARGS__)
#define TEST_FE_15(m, x, ...) m(x) TEST_FE_14(m, __VA_ARGS__)
#define TEST_FE_16(m, x, ...) m(x) TEST_FE_15(m, __VA_ARGS__)
#define TEST_FE_17(m, x, ...) m(x) TEST_FE_16(m, __VA_ARGS__)
#define TEST_FE_18(m, x, ...) m(x) TEST_FE_17(m, __VA_ARGS__)
#define TEST_FE_19(m, x, ...) m(x) TEST_FE_18(m, __VA_ARGS__)
#define TEST_FE_20(m, x, ...) m(x) TEST_FE_19(m, __VA_ARGS__)
#define TEST_FE_21(m, x, ...) m(x) TEST_FE_20(m, __VA_ARGS__)
#define TEST_FE_22(m, x, ...) m(x) TEST_FE_21(m, __VA_ARGS__)
#define TEST_FE_23(m, x, ...) m(x) TEST_FE_22(m, __VA_ARGS__)
#define TEST_FE_24(m, x, ...) m(x) TEST_FE_23(m, __VA_ARGS__)
#define TEST_FE_25(m, x, ...) m(x) TEST_FE_24(m, __VA_ARGS__)
#define TEST_FE_26(m, x, ...) m(x) TEST_FE_25(m, __VA_ARGS__)
#define TEST_FE_27(m, x, ...) m(x) TEST_FE_26(m, __VA_ARGS__)
#define TEST_FE_28(m, x, ...) m(x) TEST_FE_27(m, __VA_ARGS__)
#define TEST_FE_29(m, x, ...) m(x) TEST_FE_28(m, __VA_ARGS__)
#define TEST_FE_30(m, x, ...) m(x) TEST_FE_29(m, __VA_ARGS__)
#define TEST_FE_31(m, x, ...) m(x) TEST_FE_30(m, __VA_ARGS__)
#define TEST_FE_32(m, x, ...) m(x) TEST_FE_31(m, __VA_ARGS__)
#define TEST_FE_33(m, x, ...) m(x) TEST_FE_32(m, __VA_ARGS__)
#define TEST_FE_34(m, x, ...) m(x) TEST_FE_33(m, __VA_ARGS__)
#define TEST_FE_35(m, x, ...) m(x) TEST_FE_34(m, __VA_ARGS__)
#define TEST_FE_36(m, x, ...) m(x) TEST_FE_35(m, __VA_ARGS__)
#define TEST_FE_37(m, x, ...) m(x) TEST_FE_36(m, __VA_ARGS__)
#define TEST_FE_38(m, x, ...) m(x) TEST_FE_37(m, __VA_ARGS__)
#define TEST_FE_39(m, x, ...) m(x) TEST_FE_38(m, __VA_ARGS__)
#define TEST_FE_40(m, x, ...) m(x) TEST_FE_39(m, __VA_ARGS__)
#define TEST_NARG_(...) TEST_NARG_I_(__VA_ARGS__, 40, 39, 38, 37, 36, 35, 34, 33, 32, 31, 30, 29, 28, 27, \
    26, 25, 24, 23, 22, 21, 20, 19, 18, 17, 16, 15, 14, 13, 12, 11, 10, 9, 8, 7, 6, 5, 4, 3, 2, 1, 0)
#define TEST_NARG_I_(_1, _2, _3, _4, _5, _6, _7, _8, _9, _10, _11, _12, _13, _14, _15, _16, _17, _18, \
    _19, _20, _21, _22, _23, _24, _25, _26, _27, _28, _29, _30, _31, _32, _33, _34, _35, _36, _37,    \
    _38, _39, _40, N, ...) N
#define TEST_CAT_(a, b) TEST_CAT_I_(a, b)
#define TEST_CAT_I_(a, b) a##b

/* defines main() running the listed test functions in order */
#define TEST_MAIN(...)                                                                 \
    int main(int argc, char **argv) {                                                  \
        static const TestCase cases[] = {                                              \
            TEST_CAT_(TEST_FE_, TEST_NARG_(__VA_ARGS__))(TEST_ENTRY_, __VA_ARGS__)};   \
        return test_run_all(cases, (int)(sizeof cases / sizeof cases[0]), argc, argv); \
    }

#endif
