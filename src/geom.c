/* Exact integer predicates and float distances (see include/nspp/geom.h). */
#include <math.h>

#include <nspp/geom.h>

#include "nspp_math.h"

/* Not inlined: only the validation and the integer predicates call it (set-up time, not
 * the plan), and each inlined copy is two 64-bit products of flash the firmware image
 * cannot spare. */
__attribute__((noinline)) int64_t nspp_geom_orient(nspp_point a, nspp_point b, nspp_point c)
{
    /* With |coord| <= 2^30 each difference fits 32 bits and each product 62 bits.
     * The result is twice a triangle's area inside a 2^31-wide square, so it is at most
     * 2^62 in magnitude: the subtraction cannot overflow either. */
    const int64_t abx = (int64_t)b.x - a.x, aby = (int64_t)b.y - a.y;
    const int64_t acx = (int64_t)c.x - a.x, acy = (int64_t)c.y - a.y;
    return abx * acy - aby * acx;
}

static int sign64(int64_t v)
{
    return (v > 0) - (v < 0);
}

/* p on the closed segment [a, b], given orient(a, b, p) == 0. */
static bool in_box(nspp_point a, nspp_point b, nspp_point p)
{
    const int32_t lox = a.x < b.x ? a.x : b.x, hix = a.x < b.x ? b.x : a.x;
    const int32_t loy = a.y < b.y ? a.y : b.y, hiy = a.y < b.y ? b.y : a.y;
    return p.x >= lox && p.x <= hix && p.y >= loy && p.y <= hiy;
}

nspp_isect nspp_geom_segments_intersect(nspp_point a, nspp_point b, nspp_point c, nspp_point d)
{
    const int o1 = sign64(nspp_geom_orient(c, d, a));
    const int o2 = sign64(nspp_geom_orient(c, d, b));
    const int o3 = sign64(nspp_geom_orient(a, b, c));
    const int o4 = sign64(nspp_geom_orient(a, b, d));
    /* Each segment strictly separates the other's endpoints: one interior crossing. */
    if (o1 * o2 < 0 && o3 * o4 < 0)
        return NSPP_ISECT_PROPER;
    /* Otherwise they meet only if an endpoint lies on the other segment (this covers
     * T-junctions, shared endpoints, collinear overlap and degenerate point segments). */
    if ((o1 == 0 && in_box(c, d, a)) || (o2 == 0 && in_box(c, d, b)) ||
        (o3 == 0 && in_box(a, b, c)) || (o4 == 0 && in_box(a, b, d)))
        return NSPP_ISECT_TOUCH;
    return NSPP_ISECT_NONE;
}

int nspp_geom_point_in_polygon(const nspp_point *poly, int n, nspp_point p)
{
    NSPP_ASSERT(poly != NULL || n <= 0);
    int inside = 0;
    for (int i = 0, j = n - 1; i < n; j = i++) {
        const nspp_point a = poly[j], b = poly[i];
        const int64_t o = nspp_geom_orient(a, b, p);
        if (o == 0 && in_box(a, b, p))
            return -1;
        /* Ray to +x; half-open rule on y so a vertex on the ray counts once. */
        if ((a.y > p.y) != (b.y > p.y)) {
            /* Upward edge crosses right of p when p is left of it (o > 0), downward
             * edge when p is right of it (o < 0). */
            if ((b.y > a.y) ? (o > 0) : (o < 0))
                inside ^= 1;
        }
    }
    return inside;
}

int nspp_geom_point_in_polygon_f(const nspp_point *poly, int n, nspp_vec p)
{
    NSPP_ASSERT(poly != NULL || n <= 0);
    int inside = 0;
    for (int i = 0, j = n - 1; i < n; j = i++) {
        const float ax = (float)poly[j].x, ay = (float)poly[j].y;
        const float bx = (float)poly[i].x, by = (float)poly[i].y;
        if ((ay > p.y) != (by > p.y)) {
            const float o = (bx - ax) * (p.y - ay) - (by - ay) * (p.x - ax);
            if ((by > ay) ? (o > 0.0f) : (o < 0.0f))
                inside ^= 1;
        }
    }
    return inside;
}

float nspp_geom_dist_point_segment(nspp_vec p, nspp_vec a, nspp_vec b)
{
    const float ux = b.x - a.x, uy = b.y - a.y;
    const float wx = p.x - a.x, wy = p.y - a.y;
    const float len2 = ux * ux + uy * uy;
    const float dot = wx * ux + wy * uy;
    /* Nearest point is a (also for a degenerate segment). */
    if (dot <= 0.0f || len2 <= 0.0f)
        return sqrtf(wx * wx + wy * wy);
    /* Nearest point is b. */
    if (dot >= len2) {
        const float vx = p.x - b.x, vy = p.y - b.y;
        return sqrtf(vx * vx + vy * vy);
    }
    /* Nearest point is interior: perpendicular distance |cross| / |u|. */
    const float cross = ux * wy - uy * wx;
    return fabsf(cross) / sqrtf(len2);
}

float nspp_geom_dist_point_polygon(nspp_vec p, const nspp_point *poly, int n)
{
    NSPP_ASSERT(poly != NULL || n <= 0);
    if (n <= 0)
        return INFINITY;
    if (nspp_geom_point_in_polygon_f(poly, n, p))
        return 0.0f;
    float best = INFINITY;
    for (int i = 0, j = n - 1; i < n; j = i++) {
        const float d = nspp_geom_dist_point_segment(p, nspp_vec_of(poly[j]), nspp_vec_of(poly[i]));
        if (d < best)
            best = d;
    }
    return best;
}

static float orient_f(nspp_vec a, nspp_vec b, nspp_vec c)
{
    return (b.x - a.x) * (c.y - a.y) - (b.y - a.y) * (c.x - a.x);
}

float nspp_geom_dist_segment_segment(nspp_vec a, nspp_vec b, nspp_vec c, nspp_vec d)
{
    /* Crossing segments are at distance 0; otherwise the minimum is attained at an
     * endpoint of one of them. */
    const float o1 = orient_f(c, d, a), o2 = orient_f(c, d, b);
    const float o3 = orient_f(a, b, c), o4 = orient_f(a, b, d);
    if (((o1 > 0.0f && o2 < 0.0f) || (o1 < 0.0f && o2 > 0.0f)) &&
        ((o3 > 0.0f && o4 < 0.0f) || (o3 < 0.0f && o4 > 0.0f)))
        return 0.0f;
    float best = nspp_geom_dist_point_segment(a, c, d);
    float t = nspp_geom_dist_point_segment(b, c, d);
    if (t < best)
        best = t;
    t = nspp_geom_dist_point_segment(c, a, b);
    if (t < best)
        best = t;
    t = nspp_geom_dist_point_segment(d, a, b);
    if (t < best)
        best = t;
    return best;
}

/* Signed 128-bit accumulator for shoelace sums of up to NSPP_MAX_POLY_VERTICES terms of
 * 62 bits (int64 alone could overflow; 32-bit targets have no __int128). */
typedef struct acc128 {
    int64_t hi;
    uint64_t lo;
} acc128;

static void acc_add(acc128 *s, int64_t v)
{
    const uint64_t lo = s->lo + (uint64_t)v;
    s->hi += (v < 0 ? -1 : 0) + (lo < s->lo ? 1 : 0);
    s->lo = lo;
}

/* Twice the signed area, fan from poly[0]. */
static acc128 twice_area(const nspp_point *poly, int n)
{
    acc128 s = {0, 0};
    for (int i = 1; i + 1 < n; i++)
        acc_add(&s, nspp_geom_orient(poly[0], poly[i], poly[i + 1]));
    return s;
}

float nspp_geom_polygon_area(const nspp_point *poly, int n)
{
    NSPP_ASSERT(poly != NULL || n <= 0);
    if (n < 3)
        return 0.0f;
    acc128 s = twice_area(poly, n);
    /* Convert the magnitude (value = hi * 2^64 + lo) so small negative areas keep
     * their digits, then restore the sign. */
    const bool neg = s.hi < 0;
    if (neg) {
        s.lo = ~s.lo + 1u;
        s.hi = ~s.hi + (s.lo == 0 ? 1 : 0);
    }
    const float v = nspp_math_u64f((uint64_t)s.hi) * 18446744073709551616.0f + nspp_math_u64f(s.lo);
    return neg ? -0.5f * v : 0.5f * v;
}

/* Sign of p + q without overflow (|p|, |q| <= 2^62 each may still sum past 2^63). */
static int sign_sum(int64_t p, int64_t q)
{
    if ((p >= 0) == (q >= 0))
        return sign64(p) != 0 ? sign64(p) : sign64(q);
    return sign64(p + q);
}

/* Adjacent edges a->b, b->c overlap when they fold back onto each other. */
static bool adjacent_overlap(nspp_point a, nspp_point b, nspp_point c)
{
    if (nspp_geom_orient(a, b, c) != 0)
        return false;
    const int64_t ux = (int64_t)a.x - b.x, uy = (int64_t)a.y - b.y;
    const int64_t vx = (int64_t)c.x - b.x, vy = (int64_t)c.y - b.y;
    return sign_sum(ux * vx, uy * vy) > 0;
}

nspp_status nspp_geom_polygon_validate(const nspp_point *poly, int n)
{
    NSPP_ASSERT(poly != NULL || n <= 0);
    if (n < 3)
        return NSPP_ERR_INVALID;
    if (n > NSPP_MAX_POLY_VERTICES)
        return NSPP_ERR_CAPACITY;
    /* One pass for both: any vertex out of range is NSPP_ERR_RANGE before repeated
     * consecutive vertices (a zero-length edge) are NSPP_ERR_INVALID. */
    int repeated = 0;
    for (int i = 0; i < n; i++) {
        const nspp_point a = poly[i], b = poly[i + 1 < n ? i + 1 : 0];
        if (a.x > NSPP_GEOM_MAX_COORD || a.x < -NSPP_GEOM_MAX_COORD || a.y > NSPP_GEOM_MAX_COORD ||
            a.y < -NSPP_GEOM_MAX_COORD)
            return NSPP_ERR_RANGE;
        repeated |= a.x == b.x && a.y == b.y;
    }
    if (repeated)
        return NSPP_ERR_INVALID;
    /* No area test: a polygon that passes the edge tests below is simple (its edges
     * meet only where consecutive ones share a vertex), so it encloses a region and its
     * area is not zero; one of zero area (all vertices on a line, or edges cancelling)
     * folds an edge back onto its neighbour or meets a non-adjacent edge. */
    for (int i = 0; i < n; i++) {
        const nspp_point a = poly[i], b = poly[i + 1 < n ? i + 1 : 0];
        /* Adjacent edge i+1 shares b: it may only meet edge i there. */
        if (adjacent_overlap(a, b, poly[(i + 2) % n]))
            return NSPP_ERR_INVALID;
        /* Non-adjacent edges must not meet at all. */
        for (int j = i + 2; j < n; j++) {
            if (i == 0 && j == n - 1)
                continue; /* edge n-1 is adjacent to edge 0 */
            if (nspp_geom_segments_intersect(a, b, poly[j], poly[j + 1 < n ? j + 1 : 0]) != NSPP_ISECT_NONE)
                return NSPP_ERR_INVALID;
        }
    }
    return NSPP_OK;
}
