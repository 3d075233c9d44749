/* One test source for the host and the target.
 *
 * Every core test file (tests/test_<module>.c) includes this header instead of
 * <cmocka.h> and is written with cmocka's assertion names. On the host (the default) it
 * is cmocka itself. Built with -DNSPP_CHECK_TARGET for the Cortex-M4F (cmocka has no
 * arm-none-eabi build), the same names map onto the firmware harness (fw_test.h): a
 * failed assertion prints file:line and the expression and ends that test, the next
 * test runs, and the image exits with the number of failed tests.
 *
 *   static void test_geom_orient_sign(void **state)
 *   {
 *       (void)state;
 *       assert_true(nspp_geom_orient(a, b, c) > 0);
 *   }
 *   int main(void)
 *   {
 *       const struct CMUnitTest tests[] = { cmocka_unit_test(test_geom_orient_sign) };
 *       return cmocka_run_group_tests(tests, NULL, NULL);
 *   }
 *
 * CHECK_ON_TARGET is 1 on the target, 0 on the host, for the few checks that only mean
 * something on one of them (the target's ABI and FPU; a data file read from the host's
 * file system). On the target expect_assert_failure() checks nothing: a failed
 * NSPP_ASSERT traps there (a fault ends the image), so only the host can catch it. */
#ifndef NSPP_TESTS_CHECK_H
#define NSPP_TESTS_CHECK_H

#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>

#ifndef NSPP_CHECK_TARGET

#include <cmocka.h>
#define CHECK_ON_TARGET 0

#else

#include <stdio.h>
#include <string.h>

#include "fw_test.h"
#define CHECK_ON_TARGET 1

#define assert_true(c) FW_CHECK(c)
#define assert_false(c) FW_CHECK(!(c))
#define assert_null(p) FW_CHECK((p) == NULL)
#define assert_non_null(p) FW_CHECK((p) != NULL)
#define assert_int_equal(a, b) FW_CHECK_EQ(a, b)
#define assert_int_not_equal(a, b) FW_CHECK_NE(a, b)
#define assert_float_equal(a, b, eps) FW_CHECK_NEAR(a, b, eps)
#define assert_in_range(v, lo, hi) FW_CHECK((v) >= (lo) && (v) <= (hi))
#define assert_memory_equal(a, b, n) FW_CHECK(memcmp((a), (b), (n)) == 0)
#define assert_string_equal(a, b) FW_CHECK(strcmp((a), (b)) == 0)
#define assert_string_not_equal(a, b) FW_CHECK(strcmp((a), (b)) != 0)
#define expect_assert_failure(call) ((void)0)
#define skip() fw_skip(__FILE__, __LINE__)
#define fail_msg(...) fw_fail_msg(__FILE__, __LINE__, __VA_ARGS__)
#define print_message(...) printf(__VA_ARGS__)
#define print_error(...) printf(__VA_ARGS__)

#define CMUnitTest fw_test
#define cmocka_unit_test(f) FW_TEST(f)
#define cmocka_run_group_tests(tests, setup, teardown) fw_run(__FILE__, (tests), FW_COUNT(tests))

#endif

#endif
