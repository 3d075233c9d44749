/* Internal float helpers shared by the library sources (not installed, not public API).
 *
 * Why: on the Cortex-M4F, newlib's cosf/sinf pull the large-argument reduction
 * (__ieee754_rem_pio2f, __kernel_rem_pio2f, scalbnf: ~2.5 KiB), atan2f another ~1 KiB,
 * and lroundf/ceilf/floorf/fminf/fmaxf are out-of-line calls. The library only needs
 * angles of a few turns, so small polynomial versions do.
 *
 * The trigonometric functions are out of line in src/nspp_math.c (one copy in the image).
 *
 * Accuracy (checked against libm on the host by tests/test_math.c, in float):
 *   nspp_sinf, nspp_cosf, nspp_sincosf: |error| <= 2e-7 absolute for |x| <= 1000 rad,
 *     <= 1e-6 for |x| <= 6000 rad (the reduction constant has 12-bit pieces, exact for
 *     |k| < 4096 quarter turns). Non-finite x gives NaN. Cost: one reduction + 2 short
 *     polynomials, no division, no table.
 *   nspp_atan2f: |error| <= 4e-7 rad for finite (y, x); atan2f's quadrant and signed-zero
 *     rules (atan2f(+-0, -0) = +-pi, atan2f(+-0, +0) = +-0). Infinite arguments are not
 *     supported (NaN). One or two divisions.
 *   nspp_roundi: exactly lroundf (half away from zero) for |x| < 2^31; NaN is not allowed.
 *   nspp_ceili, nspp_floori: exactly ceilf/floorf for |x| < 2^31, as int32_t.
 *     Out of that range (or NaN) the conversion is undefined behaviour, not a large
 *     value: a caller whose x comes from data range-checks x in float first (see
 *     push_segment in src/gvd.c); a check on the converted int comes too late. The
 *     test build's -fsanitize=float-cast-overflow reports any miss.
 *   nspp_minf, nspp_maxf: a < b ? a : b (no NaN handling, unlike fminf/fmaxf).
 *   nspp_math_u64f, nspp_math_i64f: (float) of a 64-bit integer, correctly rounded (the
 *     same value as the C conversion), without libgcc's __aeabi_ul2f/l2f on 32-bit
 *     targets: one 32-bit conversion of the top bits with a sticky bit, then an exact
 *     power-of-two scale.
 */
#ifndef NSPP_MATH_H
#define NSPP_MATH_H

#include <math.h>
#include <stdint.h>

static inline float nspp_minf(float a, float b)
{
    return a < b ? a : b;
}

static inline float nspp_maxf(float a, float b)
{
    return a > b ? a : b;
}

/* Truncation is exact for |x| < 2^31; x - trunc(x) is exact in float. */
static inline int32_t nspp_roundi(float x)
{
    int32_t r = (int32_t)x;
    const float f = x - (float)r;
    if (f >= 0.5f)
        r++;
    else if (f <= -0.5f)
        r--;
    return r;
}

static inline int32_t nspp_floori(float x)
{
    const int32_t r = (int32_t)x;
    return (float)r > x ? r - 1 : r;
}

static inline int32_t nspp_ceili(float x)
{
    const int32_t r = (int32_t)x;
    return (float)r < x ? r + 1 : r;
}

/* (float)v, correctly rounded (src/nspp_math.c). */
float nspp_math_u64f(uint64_t v);
float nspp_math_i64f(int64_t v);

/* sin and cos of x (src/nspp_math.c). */
void nspp_math_sincosf(float x, float *s, float *c);

/* atan2(y, x) (src/nspp_math.c). */
float nspp_math_atan2f(float y, float x);

static inline void nspp_sincosf(float x, float *s, float *c)
{
    nspp_math_sincosf(x, s, c);
}

static inline float nspp_sinf(float x)
{
    float s, c;
    nspp_math_sincosf(x, &s, &c);
    return s;
}

static inline float nspp_cosf(float x)
{
    float s, c;
    nspp_math_sincosf(x, &s, &c);
    return c;
}

static inline float nspp_atan2f(float y, float x)
{
    return nspp_math_atan2f(y, x);
}

#endif
