/* Internal float helpers shared by the library sources (not installed, not public API).
 *
 * Why: on the Cortex-M4F, newlib's cosf/sinf pull the large-argument reduction
 * (__ieee754_rem_pio2f, __kernel_rem_pio2f, scalbnf: ~2.5 KiB), atan2f another ~1 KiB,
 * and lroundf/ceilf/floorf/fminf/fmaxf are out-of-line calls. The library only needs
 * angles of a few turns, so small polynomial versions do.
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
 *   nspp_minf, nspp_maxf: a < b ? a : b (no NaN handling, unlike fminf/fmaxf).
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

/* sin and cos of x. Reduction r = x - k pi/2 with k the nearest integer (pi/2 in three
 * pieces, the first two with 12 significant bits so k * piece is exact for |k| < 4096),
 * then Taylor polynomials on |r| <= pi/4: sin to r^9 (truncation < 3e-9), cos to r^10
 * (< 2e-10). */
static inline void nspp_sincosf(float x, float *s, float *c)
{
    if (!(fabsf(x) < 1e7f)) {
        *s = *c = x - x + NAN;
        return;
    }
    const float q = x * 0.636619772f;
    const int32_t k = (int32_t)(q + (q >= 0.0f ? 0.5f : -0.5f));
    const float fk = (float)k;
    const float r = ((x - fk * 1.5703125f) - fk * 4.837512969970703e-4f) - fk * 7.549790126404332e-8f;
    const float r2 = r * r;
    const float sn = r + r * r2 * (-1.0f / 6.0f + r2 * (1.0f / 120.0f + r2 * (-1.0f / 5040.0f + r2 * (1.0f / 362880.0f))));
    const float cs =
        1.0f + r2 * (-0.5f + r2 * (1.0f / 24.0f + r2 * (-1.0f / 720.0f + r2 * (1.0f / 40320.0f - r2 * (1.0f / 3628800.0f)))));
    switch ((uint32_t)k & 3u) {
    case 0: *s = sn; *c = cs; break;
    case 1: *s = cs; *c = -sn; break;
    case 2: *s = -sn; *c = -cs; break;
    default: *s = -cs; *c = sn; break;
    }
}

static inline float nspp_sinf(float x)
{
    float s, c;
    nspp_sincosf(x, &s, &c);
    return s;
}

static inline float nspp_cosf(float x)
{
    float s, c;
    nspp_sincosf(x, &s, &c);
    return c;
}

/* atan of t in [0, 1]: above tan(pi/12) use atan t = pi/6 + atan((t - 1/sqrt3) / (1 + t/sqrt3)),
 * so the series runs on |u| <= tan(pi/12) = 0.268; odd Taylor terms to u^13 (truncation
 * u^15 / 15 < 2e-10). */
static inline float nspp_atan01(float t)
{
    float base = 0.0f;
    if (t > 0.267949194f) {
        t = (t - 0.577350269f) / (1.0f + 0.577350269f * t);
        base = 0.523598776f;
    }
    const float u2 = t * t;
    const float p =
        t + t * u2 *
                (-1.0f / 3.0f +
                 u2 * (1.0f / 5.0f + u2 * (-1.0f / 7.0f + u2 * (1.0f / 9.0f + u2 * (-1.0f / 11.0f + u2 * (1.0f / 13.0f))))));
    return base + p;
}

static inline float nspp_atan2f(float y, float x)
{
    const float ax = fabsf(x), ay = fabsf(y);
    float a;
    if (ay <= ax)
        a = ax > 0.0f ? nspp_atan01(ay / ax) : 0.0f;
    else
        a = 1.57079633f - nspp_atan01(ax / ay);
    if (signbit(x))
        a = 3.14159265f - a;
    return signbit(y) ? -a : a;
}

#endif
