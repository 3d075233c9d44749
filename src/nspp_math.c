/* Float sin/cos and atan2 for the library (see src/nspp_math.h for the error bounds). */
#include <string.h>

#include "nspp_math.h"

/* v = hi 2^32 + lo. With hi != 0, shift v left by s = clz(hi) so bit 63 is set; its top
 * 32 bits `top` then hold the 24 kept bits and 8 rounding bits, and every lower bit only
 * matters as "something below": OR-ing it into bit 0 (sticky) makes the one rounding of
 * (float)top the correct rounding of v / 2^(32 - s). The scale 2^(32 - s), 1 <= 32 - s
 * <= 32, is built from its exponent bits and multiplies exactly (result < 2^64). */
float nspp_math_u64f(uint64_t v)
{
    const uint32_t hi = (uint32_t)(v >> 32), lo = (uint32_t)v;
    if (hi == 0u)
        return (float)lo;
    const unsigned s = (unsigned)__builtin_clz(hi);
    const uint32_t top = s == 0u ? hi : (hi << s) | (lo >> (32u - s));
    const uint32_t rest = lo << s; /* s <= 31 */
    const uint32_t bits = (127u + 32u - s) << 23;
    float scale;
    memcpy(&scale, &bits, sizeof scale);
    return (float)(top | (rest != 0u ? 1u : 0u)) * scale;
}

float nspp_math_i64f(int64_t v)
{
    if (v >= INT32_MIN && v <= INT32_MAX)
        return (float)(int32_t)v;
    /* 0 - (uint64_t)v is |v| for every int64 (INT64_MIN included). */
    return v < 0 ? -nspp_math_u64f(0u - (uint64_t)v) : nspp_math_u64f((uint64_t)v);
}

/* sin and cos of x. Reduction r = x - k pi/2 with k the nearest integer (pi/2 in three
 * pieces, the first two with 12 significant bits so k * piece is exact for |k| < 4096),
 * then Taylor polynomials on |r| <= pi/4: sin to r^9 (truncation < 3e-9), cos to r^10
 * (< 2e-10). */
void nspp_math_sincosf(float x, float *s, float *c)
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

/* atan of t in [0, 1]: above tan(pi/12) use atan t = pi/6 + atan((t - 1/sqrt3) / (1 + t/sqrt3)),
 * so the series runs on |u| <= tan(pi/12) = 0.268; odd Taylor terms to u^13 (truncation
 * u^15 / 15 < 2e-10). */
static float atan01(float t)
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

float nspp_math_atan2f(float y, float x)
{
    const float ax = fabsf(x), ay = fabsf(y);
    float a;
    if (ay <= ax)
        a = ax > 0.0f ? atan01(ay / ax) : 0.0f;
    else
        a = 1.57079633f - atan01(ax / ay);
    if (signbit(x))
        a = 3.14159265f - a;
    return signbit(y) ? -a : a;
}
