/* Portable 128-bit signed integers for the exact Voronoi predicates (internal).
 * Two's complement in two 64-bit words; with a compiler that has __int128 the same
 * operations use it (identical results, it is only a speed path). Only what the
 * predicates need: 64 x 64 -> 128 products, sums, differences, sign and comparison. */
#ifndef NSPP_VORONOI_WIDE_H
#define NSPP_VORONOI_WIDE_H

#include <stdint.h>

#if defined(__SIZEOF_INT128__) && !defined(NSPP_VORONOI_PORTABLE_WIDE)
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
#else
typedef struct vw_i128 {
    uint64_t hi, lo;
} vw_i128;

/* Unsigned 64 x 64 -> 128 product by 32-bit halves. */
static vw_i128 vw_umul(uint64_t a, uint64_t b)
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

static vw_i128 vw_mul(int64_t a, int64_t b)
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
#endif


/* High and low 64-bit words of a (two's complement). */
static inline void vw_words(vw_i128 a, uint64_t *hi, uint64_t *lo)
{
#if defined(__SIZEOF_INT128__) && !defined(NSPP_VORONOI_PORTABLE_WIDE)
    *hi = (uint64_t)(a >> 64);
    *lo = (uint64_t)a;
#else
    *hi = a.hi;
    *lo = a.lo;
#endif
}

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

static void vw_mul4(vw_i128 a, vw_i128 b, uint32_t r[8])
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

static int vw_mulcmp(vw_i128 a, vw_i128 b, vw_i128 c, vw_i128 d)
{
    uint32_t l[8], r[8];
    vw_mul4(a, b, l);
    vw_mul4(c, d, r);
    for (int i = 7; i >= 0; i--)
        if (l[i] != r[i])
            return l[i] > r[i] ? 1 : -1;
    return 0;
}

#if NSPP_VORONOI_WIDE /* multiword integers: only the wide path */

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

static vw_big vw_big_mul(const vw_big *a, const vw_big *b)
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
static vw_big vw_big_addsub(const vw_big *a, const vw_big *b, int sgn)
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
#endif /* NSPP_VORONOI_WIDE */

#endif /* NSPP_VORONOI_WIDE_H */
