#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>

/* The library's internal float helpers (src/nspp_math.h), checked against double libm. */
#include "../src/nspp_math.h"

static uint64_t rng_next(uint64_t *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return *s >> 11;
}
/* Uniform float in [lo, hi]. */
static float rng_float(uint64_t *s, double lo, double hi)
{
    return (float)(lo + (hi - lo) * ((double)rng_next(s) / 9007199254740992.0));
}

static void check_sincos_range(double lim, double tol, int n, uint64_t seed)
{
    double worst = 0.0;
    for (int i = 0; i < n; i++) {
        const float x = rng_float(&seed, -lim, lim);
        float s, c;
        nspp_sincosf(x, &s, &c);
        const double es = fabs((double)s - sin((double)x)), ec = fabs((double)c - cos((double)x));
        worst = fmax(worst, fmax(es, ec));
        assert_true(es <= tol && ec <= tol);
        assert_true(nspp_sinf(x) == s && nspp_cosf(x) == c);
    }
    print_message("sincos |x| <= %g: max error %.3g (bound %.3g)\n", lim, worst, tol);
}

static void test_math_sincos_small_angles(void **state)
{
    (void)state;
    check_sincos_range(2.0 * 3.14159265358979, 2e-7, 200000, 1);
}

static void test_math_sincos_large_angles(void **state)
{
    (void)state;
    check_sincos_range(1000.0, 2e-7, 100000, 2);
    check_sincos_range(6000.0, 1e-6, 100000, 3);
}

static void test_math_sincos_special_points(void **state)
{
    (void)state;
    /* Quadrant boundaries and exact values. */
    const float xs[] = {0.0f, -0.0f, 0.785398163f, -0.785398163f, 1.57079633f, 3.14159265f, -3.14159265f,
                        4.71238898f, 6.28318531f, 1e-20f, -1e-20f, 100.0f};
    for (size_t i = 0; i < sizeof(xs) / sizeof(xs[0]); i++) {
        float s, c;
        nspp_sincosf(xs[i], &s, &c);
        assert_true(fabs((double)s - sin((double)xs[i])) <= 2e-7);
        assert_true(fabs((double)c - cos((double)xs[i])) <= 2e-7);
        assert_true(s >= -1.0f && s <= 1.0f && c >= -1.0f && c <= 1.0f);
    }
    assert_true(nspp_sinf(0.0f) == 0.0f && nspp_cosf(0.0f) == 1.0f);
    assert_true(isnan(nspp_sinf(NAN)) && isnan(nspp_cosf(INFINITY)) && isnan(nspp_sinf(-INFINITY)));
}

static void test_math_atan2_random(void **state)
{
    (void)state;
    uint64_t seed = 4;
    double worst = 0.0;
    for (int i = 0; i < 300000; i++) {
        /* Mixed magnitudes: ratios from 1e-6 to 1e6 and everything in between. */
        const float sy = rng_float(&seed, -1.0, 1.0), sx = rng_float(&seed, -1.0, 1.0);
        const float ey = rng_float(&seed, -6.0, 6.0), ex = rng_float(&seed, -6.0, 6.0);
        const float y = sy * powf(10.0f, ey), x = sx * powf(10.0f, ex);
        const double e = fabs((double)nspp_atan2f(y, x) - atan2((double)y, (double)x));
        worst = fmax(worst, e);
        assert_true(e <= 4e-7);
    }
    print_message("atan2: max error %.3g (bound 4e-7)\n", worst);
}

static void test_math_atan2_axes_and_zeros(void **state)
{
    (void)state;
    const float v[] = {0.0f, -0.0f, 1.0f, -1.0f, 3.5f, -1e-30f, 1e30f};
    for (size_t i = 0; i < sizeof(v) / sizeof(v[0]); i++)
        for (size_t j = 0; j < sizeof(v) / sizeof(v[0]); j++) {
            const float y = v[i], x = v[j];
            const float a = nspp_atan2f(y, x);
            const double ref = atan2((double)y, (double)x);
            assert_true(fabs((double)a - ref) <= 4e-7);
            assert_true(!signbit(a) == !signbit(ref)); /* signed zeros and the sign of pi */
        }
    /* The tan(pi/12) switch point and t = 1 from both sides. */
    const float t[] = {0.267949194f, 0.26794919f, 0.2679492f, 0.999999f, 1.0f, 1.000001f};
    for (size_t i = 0; i < sizeof(t) / sizeof(t[0]); i++)
        assert_true(fabs((double)nspp_atan2f(t[i], 1.0f) - atan((double)t[i])) <= 4e-7);
}

static void test_math_round_floor_ceil_exact(void **state)
{
    (void)state;
    const float xs[] = {0.0f, -0.0f, 0.5f, -0.5f, 1.5f, -1.5f, 2.5f, -2.5f, 0.49999997f, -0.49999997f,
                        0.50000006f, 1e-30f, -1e-30f, 8388607.5f, -8388607.5f, 8388609.0f, 2e9f, -2e9f,
                        123.999f, -123.999f, 7.0f, -7.0f};
    for (size_t i = 0; i < sizeof(xs) / sizeof(xs[0]); i++) {
        assert_int_equal(nspp_roundi(xs[i]), (int32_t)lroundf(xs[i]));
        assert_int_equal(nspp_floori(xs[i]), (int32_t)floorf(xs[i]));
        assert_int_equal(nspp_ceili(xs[i]), (int32_t)ceilf(xs[i]));
    }
    uint64_t seed = 5;
    for (int i = 0; i < 200000; i++) {
        const float x = rng_float(&seed, -3e4, 3e4) * ((i & 1) ? 1.0f : 1e-3f);
        assert_int_equal(nspp_roundi(x), (int32_t)lroundf(x));
        assert_int_equal(nspp_floori(x), (int32_t)floorf(x));
        assert_int_equal(nspp_ceili(x), (int32_t)ceilf(x));
    }
    assert_true(nspp_minf(1.0f, 2.0f) == 1.0f && nspp_maxf(1.0f, 2.0f) == 2.0f);
    assert_true(nspp_minf(-3.0f, -4.0f) == -4.0f && nspp_maxf(-3.0f, -4.0f) == -3.0f);
}

/* nspp_math_u64f / i64f equal the C conversion (correct rounding) bit for bit: random
 * magnitudes of every bit length, halfway cases with and without a sticky bit, extremes. */
static void test_math_int64_to_float_exact(void **state)
{
    (void)state;
    const uint64_t fixed[] = {0u, 1u, 0xFFFFFFFFu, 0x100000000u, 0x1000001u, 0x100000100000000u,
                              0x1000001000000000u, 0x1000001000000001u, 0x8000008000000000u,
                              0x8000018000000000u, 0xFFFFFF7FFFFFFFFFu, 0xFFFFFF8000000000u,
                              UINT64_MAX};
    for (size_t i = 0; i < sizeof fixed / sizeof fixed[0]; i++) {
        assert_true(nspp_math_u64f(fixed[i]) == (float)fixed[i]);
        assert_true(nspp_math_i64f((int64_t)fixed[i]) == (float)(int64_t)fixed[i]);
    }
    assert_true(nspp_math_i64f(INT64_MIN) == (float)INT64_MIN);
    assert_true(nspp_math_i64f(INT64_MAX) == (float)INT64_MAX);
    uint64_t seed = 11;
    for (int i = 0; i < 200000; i++) {
        const uint64_t v = (rng_next(&seed) << 11 ^ rng_next(&seed)) >> (i % 64);
        assert_true(nspp_math_u64f(v) == (float)v);
        assert_true(nspp_math_i64f((int64_t)v) == (float)(int64_t)v);
        assert_true(nspp_math_i64f(-(int64_t)(v >> 1)) == (float)(-(int64_t)(v >> 1)));
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_math_sincos_small_angles),
        cmocka_unit_test(test_math_sincos_large_angles),
        cmocka_unit_test(test_math_sincos_special_points),
        cmocka_unit_test(test_math_atan2_random),
        cmocka_unit_test(test_math_atan2_axes_and_zeros),
        cmocka_unit_test(test_math_round_floor_ceil_exact),
        cmocka_unit_test(test_math_int64_to_float_exact),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
