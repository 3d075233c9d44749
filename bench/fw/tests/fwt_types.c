/* Cortex-M4F port of the core types tests: status names, capacity invariants. */
#include <string.h>

#include <nspp/types.h>

#include "fw_test.h"

static void test_types_status_names(void)
{
    FW_CHECK(strcmp(nspp_status_str(NSPP_OK), "NSPP_OK") == 0);
    FW_CHECK(strcmp(nspp_status_str(NSPP_ERR_INVALID), "NSPP_ERR_INVALID") == 0);
    FW_CHECK(strcmp(nspp_status_str(NSPP_ERR_CAPACITY), "NSPP_ERR_CAPACITY") == 0);
    FW_CHECK(strcmp(nspp_status_str(NSPP_ERR_NO_PATH), "NSPP_ERR_NO_PATH") == 0);
    FW_CHECK(strcmp(nspp_status_str(NSPP_ERR_RANGE), "NSPP_ERR_RANGE") == 0);
}

static void test_types_status_unknown(void)
{
    FW_CHECK(strcmp(nspp_status_str((nspp_status)-99), "NSPP_ERR_UNKNOWN") == 0);
    FW_CHECK(strcmp(nspp_status_str((nspp_status)7), "NSPP_ERR_UNKNOWN") == 0);
}

static void test_types_errors_negative(void)
{
    FW_CHECK(NSPP_OK == 0);
    FW_CHECK(NSPP_ERR_INVALID < 0 && NSPP_ERR_CAPACITY < 0 && NSPP_ERR_NO_PATH < 0 && NSPP_ERR_RANGE < 0);
}

static void test_types_layout_on_target(void)
{
    /* The ABI the library is built for: 32-bit ints and floats, 8-byte points. */
    FW_CHECK_EQ(sizeof(nspp_point), 8);
    FW_CHECK_EQ(sizeof(nspp_vec), 8);
    FW_CHECK_EQ(sizeof(nspp_disk), 12);
    FW_CHECK_EQ(sizeof(void *), 4);
    FW_CHECK_NEAR(NSPP_PI, 3.14159265f, 1e-6f);
}

static void test_types_fpu_single_precision(void)
{
    /* The FPU is on (startup enables CPACR) and computes in single precision. */
    volatile float a = 16777216.0f, one = 1.0f;
    FW_CHECK(a + one == a);
    volatile float x = 2.0f;
    float r = __builtin_sqrtf(x);
    FW_CHECK_NEAR(r * r, 2.0f, 1e-6f);
}

int main(void)
{
    static const fw_test tests[] = {
        FW_TEST(test_types_status_names),
        FW_TEST(test_types_status_unknown),
        FW_TEST(test_types_errors_negative),
        FW_TEST(test_types_layout_on_target),
        FW_TEST(test_types_fpu_single_precision),
    };
    return fw_run("types", tests, FW_COUNT(tests));
}
