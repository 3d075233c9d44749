/* The arithmetic of the exact Voronoi predicates (internal), every variant in one place:
 * - 128-bit signed integers: 64 x 64 -> 128 products, sums, differences, sign and
 *   comparison; `__int128` (NSPP_VORONOI_NATIVE_INT128) or two 64-bit words, identical
 *   results;
 * - the sign of a b - c d for 128-bit a, b, c, d (256-bit products);
 * - multiword integers for the one predicate of degree 20 (NSPP_VORONOI_INT128 only);
 * - site differences and their products: int64, or int32 and 32 x 32 -> 64 multiplies
 *   when every span is at most 1023 px (NSPP_VORONOI_INT128 0);
 * - integer -> float conversions with no int64 conversion helper on 32-bit targets
 *   (NSPP_VORONOI_NATIVE_INT64 0), each correctly rounded or within a stated bound. */
#ifndef NSPP_VORONOI_ARITH_H
#define NSPP_VORONOI_ARITH_H

#include <stdint.h>

#include <nspp/voronoi.h>

#if defined(__GNUC__)
#define ALWAYS_INLINE __attribute__((always_inline)) inline
#define OUT_OF_LINE __attribute__((noinline))
#define VOR_UNUSED __attribute__((unused)) /* helpers not every file calls */
#else
#define ALWAYS_INLINE inline
#define OUT_OF_LINE
#define VOR_UNUSED
#endif

/* A proved bound or a fast decision checked against the exact one (NSPP_VORONOI_CHECKS
 * builds only; otherwise not evaluated). */
#define VOR_CHECK(c)                                                                           \
    do {                                                                                       \
        if (NSPP_VORONOI_CHECKS)                                                               \
            NSPP_ASSERT(c);                                                                    \
    } while (0)

/* ------------------------------------------------------------------ 128-bit integers */

#if NSPP_VORONOI_NATIVE_INT128
__extension__ typedef __int128 vw_i128;

static inline vw_i128 vw_mul(int64_t a, int64_t b) { return (vw_i128)a * b; }
static inline vw_i128 vw_add(vw_i128 a, vw_i128 b) { return a + b; }
static inline vw_i128 vw_zero(void) { return 0; }
static inline vw_i128 vw_sub(vw_i128 a, vw_i128 b) { return a - b; }
static inline int vw_sign(vw_i128 a) { return (a > 0) - (a < 0); }
static inline int vw_cmp(vw_i128 a, vw_i128 b) { return (a > b) - (a < b); }
/* Same rounding as the portable path (one conversion per word), bit for bit. */
static inline float vw_to_float(vw_i128 a)
{
    return (float)(int64_t)(a >> 64) * 18446744073709551616.0f + (float)(uint64_t)a;
}
/* High and low 64-bit words of a (two's complement). */
static inline void vw_words(vw_i128 a, uint64_t *hi, uint64_t *lo)
{
    *hi = (uint64_t)(a >> 64);
    *lo = (uint64_t)a;
}
#else
typedef struct vw_i128 {
    uint64_t hi, lo;
} vw_i128;

/* Unsigned 64 x 64 -> 128 product by 32-bit halves. */
static VOR_UNUSED vw_i128 vw_umul(uint64_t a, uint64_t b)
{
    const uint64_t a0 = a & 0xffffffffu, a1 = a >> 32;
    const uint64_t b0 = b & 0xffffffffu, b1 = b >> 32;
    const uint64_t p00 = a0 * b0, p01 = a0 * b1, p10 = a1 * b0, p11 = a1 * b1;
    const uint64_t mid = (p00 >> 32) + (p01 & 0xffffffffu) + (p10 & 0xffffffffu);
    vw_i128 r;
    r.lo = (p00 & 0xffffffffu) | (mid << 32);
    r.hi = p11 + (p01 >> 32) + (p10 >> 32) + (mid >> 32);
    return r;
}

static inline vw_i128 vw_neg(vw_i128 a)
{
    vw_i128 r;
    r.lo = ~a.lo + 1u;
    r.hi = ~a.hi + (r.lo == 0 ? 1u : 0u);
    return r;
}

static VOR_UNUSED vw_i128 vw_mul(int64_t a, int64_t b)
{
    const int neg = (a < 0) != (b < 0);
    const uint64_t ua = a < 0 ? 0u - (uint64_t)a : (uint64_t)a;
    const uint64_t ub = b < 0 ? 0u - (uint64_t)b : (uint64_t)b;
    const vw_i128 p = vw_umul(ua, ub);
    return neg ? vw_neg(p) : p;
}

static inline vw_i128 vw_add(vw_i128 a, vw_i128 b)
{
    vw_i128 r;
    r.lo = a.lo + b.lo;
    r.hi = a.hi + b.hi + (r.lo < a.lo ? 1u : 0u);
    return r;
}

static inline vw_i128 vw_sub(vw_i128 a, vw_i128 b) { return vw_add(a, vw_neg(b)); }

static inline vw_i128 vw_zero(void)
{
    const vw_i128 z = {0u, 0u};
    return z;
}

static inline int vw_sign(vw_i128 a)
{
    if (a.hi >> 63)
        return -1;
    return (a.hi | a.lo) != 0;
}

static inline int vw_cmp(vw_i128 a, vw_i128 b)
{
    const int64_t ah = (int64_t)a.hi, bh = (int64_t)b.hi;
    if (ah != bh)
        return ah > bh ? 1 : -1;
    return (a.lo > b.lo) - (a.lo < b.lo);
}

/* Rounded once per word: the result is within 2 ulp, as the predicates assume. */
static inline float vw_to_float(vw_i128 a)
{
    return (float)(int64_t)a.hi * 18446744073709551616.0f + (float)a.lo;
}
static inline void vw_words(vw_i128 a, uint64_t *hi, uint64_t *lo)
{
    *hi = a.hi;
    *lo = a.lo;
}
#endif

/* Sign of a b - c d for 0 <= a, b, c, d < 2^127: 256-bit products in 32-bit limbs
 * (fixed sizes, no zeroing loops beyond the 8 result limbs). */
static inline void vw_limbs4(vw_i128 a, uint32_t m[4])
{
    uint64_t hi, lo;
    vw_words(a, &hi, &lo);
    m[0] = (uint32_t)lo;
    m[1] = (uint32_t)(lo >> 32);
    m[2] = (uint32_t)hi;
    m[3] = (uint32_t)(hi >> 32);
}

static VOR_UNUSED void vw_mul4(vw_i128 a, vw_i128 b, uint32_t r[8])
{
    uint32_t x[4], y[4];
    vw_limbs4(a, x);
    vw_limbs4(b, y);
    for (int i = 0; i < 8; i++)
        r[i] = 0;
    for (int i = 0; i < 4; i++) {
        uint64_t carry = 0;
        for (int j = 0; j < 4; j++) {
            const uint64_t t = (uint64_t)x[i] * y[j] + r[i + j] + carry;
            r[i + j] = (uint32_t)t;
            carry = t >> 32;
        }
        r[i + 4] = (uint32_t)carry;
    }
}

static VOR_UNUSED int vw_mulcmp(vw_i128 a, vw_i128 b, vw_i128 c, vw_i128 d)
{
    uint32_t l[8], r[8];
    vw_mul4(a, b, l);
    vw_mul4(c, d, r);
    for (int i = 7; i >= 0; i--)
        if (l[i] != r[i])
            return l[i] > r[i] ? 1 : -1;
    return 0;
}

/* ------------------------------------------------------------------ multiword integers */

#if NSPP_VORONOI_INT128 /* only spans above 1023 px need them */

/* Multiword signed integers (sign and magnitude, 14 x 32-bit limbs = 448 bits) for the
 * one predicate of degree 20: the order of two circle events whose positions agree to
 * float precision. Callers keep every value below 2^440 (see voronoi.c). */
#define VW_LIMBS 14
typedef struct vw_big {
    int sign; /* -1, 0, +1 */
    uint32_t m[VW_LIMBS];
} vw_big;

static inline vw_big vw_big_from_i64(int64_t v)
{
    vw_big r = {0, {0}};
    const uint64_t u = v < 0 ? 0u - (uint64_t)v : (uint64_t)v;
    r.m[0] = (uint32_t)u;
    r.m[1] = (uint32_t)(u >> 32);
    r.sign = (v > 0) - (v < 0);
    return r;
}

static inline int vw_big_cmp_mag(const vw_big *a, const vw_big *b)
{
    for (int i = VW_LIMBS - 1; i >= 0; i--)
        if (a->m[i] != b->m[i])
            return a->m[i] > b->m[i] ? 1 : -1;
    return 0;
}

/* Limbs in use (index of the top nonzero limb + 1). */
static inline int vw_big_len(const vw_big *a)
{
    int n = VW_LIMBS;
    while (n > 0 && a->m[n - 1] == 0)
        n--;
    return n;
}

static VOR_UNUSED vw_big vw_big_mul(const vw_big *a, const vw_big *b)
{
    vw_big r = {a->sign * b->sign, {0}};
    if (r.sign == 0)
        return r;
    const int la = vw_big_len(a), lb = vw_big_len(b);
    for (int i = 0; i < la; i++) {
        if (a->m[i] == 0)
            continue;
        uint64_t carry = 0;
        int j = 0;
        for (; j < lb && i + j < VW_LIMBS; j++) {
            const uint64_t t = (uint64_t)a->m[i] * b->m[j] + r.m[i + j] + carry;
            r.m[i + j] = (uint32_t)t;
            carry = t >> 32;
        }
        if (i + j < VW_LIMBS)
            r.m[i + j] = (uint32_t)carry;
    }
    return r;
}

/* a + sgn * b */
static VOR_UNUSED vw_big vw_big_addsub(const vw_big *a, const vw_big *b, int sgn)
{
    const int bs = b->sign * sgn;
    if (bs == 0)
        return *a;
    if (a->sign == 0) {
        vw_big r = *b;
        r.sign = bs;
        return r;
    }
    vw_big r = {0, {0}};
    if (a->sign == bs) {
        uint64_t carry = 0;
        for (int i = 0; i < VW_LIMBS; i++) {
            const uint64_t t = (uint64_t)a->m[i] + b->m[i] + carry;
            r.m[i] = (uint32_t)t;
            carry = t >> 32;
        }
        r.sign = bs;
        return r;
    }
    const int c = vw_big_cmp_mag(a, b);
    if (c == 0)
        return r;
    const vw_big *hi = c > 0 ? a : b, *lo = c > 0 ? b : a;
    uint64_t borrow = 0;
    for (int i = 0; i < VW_LIMBS; i++) {
        const uint64_t t = (uint64_t)hi->m[i] - lo->m[i] - borrow;
        r.m[i] = (uint32_t)t;
        borrow = (t >> 32) & 1u;
    }
    r.sign = c > 0 ? a->sign : bs;
    return r;
}

static inline int vw_big_cmp(const vw_big *a, const vw_big *b)
{
    const vw_big d = vw_big_addsub(a, b, -1);
    return d.sign;
}
#endif /* NSPP_VORONOI_INT128 */

/* ------------------------------------------------------------------ site differences */

/* A difference of two site coordinates and the products built from it. Spans up to
 * 2^20 - 1 need int64 throughout. With every span at most 1023 px (NSPP_VORONOI_INT128
 * 0) a difference, the product of two and a squared length (< 2^21) fit int32, and a
 * product of three is one 32 x 32 -> 64-bit multiply (SMULL on the Cortex-M4F instead of
 * three instructions for a 64 x 64 one). mul_small and umul_small: products of two
 * values that fit 32 bits in that case (the bounds at each use, proved; checked with
 * NSPP_VORONOI_CHECKS). */
#define SMUL(a, b) ((int64_t)(a) * (b))
#if NSPP_VORONOI_INT128
typedef int64_t sdiff;
static ALWAYS_INLINE int64_t mul_small(int64_t a, int64_t b) { return a * b; }
static ALWAYS_INLINE uint64_t umul_small(uint64_t a, uint64_t b) { return a * b; }
#else
typedef int32_t sdiff;
static ALWAYS_INLINE int64_t mul_small(int64_t a, int64_t b)
{
    VOR_CHECK(a >= INT32_MIN && a <= INT32_MAX && b >= INT32_MIN && b <= INT32_MAX);
    return (int64_t)(int32_t)a * (int32_t)b;
}
static ALWAYS_INLINE uint64_t umul_small(uint64_t a, uint64_t b)
{
    VOR_CHECK(a <= UINT32_MAX && b <= UINT32_MAX);
    return (uint64_t)(uint32_t)a * (uint32_t)b;
}
#endif

/* ------------------------------------------------------------------ to float */

/* A value below 2^31 in magnitude as float, one conversion: differences of two
 * coordinates (< 2^25: coordinates are within +-NSPP_VORONOI_COORD_LIMIT), of two sites
 * (< 2^21) and the event row limit (< 2^21). */
static inline float fl32(int64_t v)
{
    return (float)(int32_t)v;
}

/* |v| < 2^40 as float with two 32-bit conversions: the high part is exact, so one
 * rounding, equal to (float)v, and no int64 conversion helper on 32-bit targets. */
static ALWAYS_INLINE float fl40(int64_t v)
{
    VOR_CHECK(v > -((int64_t)1 << 40) && v < ((int64_t)1 << 40)); /* proved at each use */
    return (float)(int32_t)(v >> 16) * 65536.0f + (float)(int32_t)(v & 0xffff);
}

/* fl64: int64 -> float, correctly rounded. flu64: uint64 below 2^63 -> float within
 * 2 ulp. With spans <= 1023 px every value fl64 converts is below 2^40 (circle terms
 * < 2^34, bounds crossings < 2^37), so without NSPP_VORONOI_INT128 it is fl40. */
#if NSPP_VORONOI_NATIVE_INT64
static ALWAYS_INLINE float fl64(int64_t v) { return (float)v; }
static inline float flu64(uint64_t v) { return (float)(int64_t)v; }
#else
#if NSPP_VORONOI_INT128
static ALWAYS_INLINE float fl64(int64_t v)
{
    if (v > -((int64_t)1 << 40) && v < ((int64_t)1 << 40))
        return fl40(v);
    return (float)v;
}
#else
static ALWAYS_INLINE float fl64(int64_t v) { return fl40(v); }
#endif
static inline float flu64(uint64_t v)
{
    return (float)(uint32_t)(v >> 32) * 4294967296.0f + (float)(uint32_t)v;
}
#endif

/* A doubled cross product of site differences: below 2^23 for spans <= 1023 px, up to
 * 2^43 otherwise. */
#if NSPP_VORONOI_INT128
#define fl_cross fl64
#else
#define fl_cross fl32
#endif

#endif /* NSPP_VORONOI_ARITH_H */
