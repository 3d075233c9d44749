/* A tiny test harness for the Cortex-M4F unit tests (cmocka has no arm-none-eabi build).
 *
 *   static void test_geom_orient_sign(void) { FW_CHECK(nspp_geom_orient(a, b, c) > 0); }
 *   int main(void) {
 *       static const fw_test tests[] = { FW_TEST(test_geom_orient_sign), };
 *       return fw_run("geom", tests, FW_COUNT(tests));
 *   }
 *
 * A failed check prints file:line and the expression and ends that test (longjmp); the
 * next test runs. fw_run prints one line per failed test and closes with
 * "<suite>: N passed, N failed"; it returns the number of failed tests (the image's exit
 * status, carried back by QEMU semihosting). A fault (e.g. a failed NSPP_ASSERT, which
 * traps) ends the whole image with status 3 and "FAULT: ..." (see startup.c). */
#ifndef FW_TEST_H
#define FW_TEST_H

#include <stdbool.h>
#include <stdint.h>

#include "fw_io.h"

typedef struct fw_test {
    const char *name;
    void (*fn)(void);
} fw_test;

#define FW_TEST(f) {#f, f}
#define FW_COUNT(a) ((int)(sizeof(a) / sizeof((a)[0])))

void fw_fail(const char *file, int line, const char *expr);
void fw_fail_i(const char *file, int line, const char *expr, int64_t a, int64_t b);
void fw_fail_f(const char *file, int line, const char *expr, float a, float b, float eps);

/* Plain condition. */
#define FW_CHECK(c) \
    do { if (!(c)) fw_fail(__FILE__, __LINE__, #c); } while (0)
/* Integers equal; prints both values. */
#define FW_CHECK_EQ(a, b) \
    do { int64_t fw_a_ = (int64_t)(a), fw_b_ = (int64_t)(b); \
         if (fw_a_ != fw_b_) fw_fail_i(__FILE__, __LINE__, #a " == " #b, fw_a_, fw_b_); } while (0)
/* |a - b| <= eps (floats). */
#define FW_CHECK_NEAR(a, b, eps) \
    do { float fw_a_ = (a), fw_b_ = (b), fw_e_ = (eps); \
         float fw_d_ = fw_a_ > fw_b_ ? fw_a_ - fw_b_ : fw_b_ - fw_a_; \
         if (!(fw_d_ <= fw_e_)) fw_fail_f(__FILE__, __LINE__, #a " ~ " #b, fw_a_, fw_b_, fw_e_); } while (0)
/* Status equal to an expected nspp_status. */
#define FW_CHECK_STATUS(s, want) FW_CHECK_EQ((int)(s), (int)(want))

int fw_run(const char *suite, const fw_test *tests, int n);

/* Deterministic PRNG for tests (xorshift32); seed != 0. */
typedef struct fw_rng { uint32_t s; } fw_rng;
uint32_t fw_rand(fw_rng *r);
int32_t fw_rand_range(fw_rng *r, int32_t lo, int32_t hi); /* inclusive */

#endif
