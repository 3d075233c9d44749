/* A tiny test harness for the Cortex-M4F unit tests (cmocka has no arm-none-eabi build).
 * The tests themselves are the host's (tests/test_<module>.c): tests/check.h maps
 * cmocka's assertion names onto the macros below, so a test is written once.
 *
 *   static void test_geom_orient_sign(void **state) { FW_CHECK(nspp_geom_orient(a, b, c) > 0); }
 *   int main(void) {
 *       static const fw_test tests[] = { FW_TEST(test_geom_orient_sign), };
 *       return fw_run("geom", tests, FW_COUNT(tests));
 *   }
 *
 * A failed check prints file:line and the expression and ends that test (longjmp); the
 * next test runs. fw_run prints one line per failed test and closes with
 * "<suite>: N passed, N failed" (and ", N skipped" when a test skipped itself); it returns the number of failed tests (the image's exit
 * status, carried back by QEMU semihosting). A fault (e.g. a failed NSPP_ASSERT, which
 * traps) ends the whole image with status 3 and "FAULT: ..." (see startup.c). */
#ifndef FW_TEST_H
#define FW_TEST_H

#include <stdbool.h>
#include <stdint.h>

#include "fw_io.h"

typedef struct fw_test {
    const char *name;
    void (*fn)(void **state); /* cmocka's signature; state is NULL */
} fw_test;

#define FW_TEST(f) {#f, f}
#define FW_COUNT(a) ((int)(sizeof(a) / sizeof((a)[0])))

void fw_fail(const char *file, int line, const char *expr);
void fw_fail_i(const char *file, int line, const char *expr, int64_t a, int64_t b);
void fw_fail_f(const char *file, int line, const char *expr, float a, float b, float eps);
/* A failure with a printf message (cmocka's fail_msg). */
void fw_fail_msg(const char *file, int line, const char *fmt, ...) __attribute__((format(printf, 3, 4)));
/* Ends the test as skipped (cmocka's skip()): counted apart, neither passed nor failed. */
void fw_skip(const char *file, int line);

/* Plain condition. */
#define FW_CHECK(c) \
    do { if (!(c)) fw_fail(__FILE__, __LINE__, #c); } while (0)
/* Integers equal; prints both values. */
#define FW_CHECK_EQ(a, b) \
    do { int64_t fw_a_ = (int64_t)(a), fw_b_ = (int64_t)(b); \
         if (fw_a_ != fw_b_) fw_fail_i(__FILE__, __LINE__, #a " == " #b, fw_a_, fw_b_); } while (0)
/* Integers different; prints both values. */
#define FW_CHECK_NE(a, b) \
    do { int64_t fw_a_ = (int64_t)(a), fw_b_ = (int64_t)(b); \
         if (fw_a_ == fw_b_) fw_fail_i(__FILE__, __LINE__, #a " != " #b, fw_a_, fw_b_); } while (0)
/* a == b or |a - b| <= eps (floats), as cmocka's assert_float_equal. */
#define FW_CHECK_NEAR(a, b, eps) \
    do { float fw_a_ = (float)(a), fw_b_ = (float)(b), fw_e_ = (float)(eps); \
         float fw_d_ = fw_a_ > fw_b_ ? fw_a_ - fw_b_ : fw_b_ - fw_a_; \
         if (!(fw_a_ == fw_b_ || fw_d_ <= fw_e_)) fw_fail_f(__FILE__, __LINE__, #a " ~ " #b, fw_a_, fw_b_, fw_e_); } while (0)
/* Status equal to an expected nspp_status. */
#define FW_CHECK_STATUS(s, want) FW_CHECK_EQ((int)(s), (int)(want))

int fw_run(const char *suite, const fw_test *tests, int n);

/* Deterministic PRNG for tests (xorshift32); seed != 0. */
typedef struct fw_rng { uint32_t s; } fw_rng;
uint32_t fw_rand(fw_rng *r);
int32_t fw_rand_range(fw_rng *r, int32_t lo, int32_t hi); /* inclusive */

#endif
