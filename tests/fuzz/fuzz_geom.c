/* libFuzzer target: bytes -> polygon -> nspp_geom_polygon_validate; when NSPP_OK,
 * nspp_geom_point_in_polygon on the vertices and on query points from the input must
 * equal an exact (__int128) boundary test + winding number, nspp_geom_dist_point_polygon
 * is 0 inside and > 0 outside (small scales); segment-intersection classes are symmetric and equal an exact reference.
 * Input: byte 0 = vertex count (mod NSPP_MAX_POLY_VERTICES + 3: capacity errors too);
 * byte 1 bits 0-1 = scale (1, 37, 65 537, 2^30 / 127 + 1: range errors at the top);
 * then signed bytes: x, y per vertex, then query points, then 4-point segment pairs. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include <nspp/geom.h>

static void fail(const char *what, long a, long b)
{
    fprintf(stderr, "fuzz oracle: %s (%ld, %ld)\n", what, a, b);
    abort();
}

static int sgn(__int128 v) { return (v > 0) - (v < 0); }
static int orient(nspp_point a, nspp_point b, nspp_point c)
{
    return sgn((__int128)((int64_t)b.x - a.x) * ((int64_t)c.y - a.y) - (__int128)((int64_t)b.y - a.y) * ((int64_t)c.x - a.x));
}
static int on_seg(nspp_point a, nspp_point b, nspp_point p)
{
    return orient(a, b, p) == 0 && (p.x >= (a.x < b.x ? a.x : b.x)) && (p.x <= (a.x > b.x ? a.x : b.x)) &&
           (p.y >= (a.y < b.y ? a.y : b.y)) && (p.y <= (a.y > b.y ? a.y : b.y));
}
static int ref_isect(nspp_point a, nspp_point b, nspp_point c, nspp_point d)
{
    const int o1 = orient(a, b, c), o2 = orient(a, b, d), o3 = orient(c, d, a), o4 = orient(c, d, b);
    if (o1 * o2 < 0 && o3 * o4 < 0)
        return NSPP_ISECT_PROPER;
    if (on_seg(a, b, c) || on_seg(a, b, d) || on_seg(c, d, a) || on_seg(c, d, b))
        return NSPP_ISECT_TOUCH;
    return NSPP_ISECT_NONE;
}
/* 1 inside, 0 outside, -1 boundary: exact winding number. */
static int ref_pip(const nspp_point *v, int n, nspp_point p)
{
    int w = 0;
    for (int i = 0; i < n; i++) {
        const nspp_point a = v[i], b = v[(i + 1) % n];
        if (on_seg(a, b, p))
            return -1;
        if (a.y <= p.y) {
            if (b.y > p.y && orient(a, b, p) > 0)
                w++;
        } else if (b.y <= p.y && orient(a, b, p) < 0)
            w--;
    }
    return w != 0;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static const int32_t scale[4] = {1, 37, 65537, (int32_t)((1L << 30) / 127 + 1)};
    nspp_point poly[NSPP_MAX_POLY_VERTICES + 3] = {{0}};
    if (size < 2)
        return 0;
    const int n = data[0] % (NSPP_MAX_POLY_VERTICES + 3);
    const int32_t s = scale[data[1] & 3];
    size_t k = 2;
    int got = 0;
    for (; got < n && k + 1 < size; got++, k += 2)
        poly[got] = (nspp_point){(int8_t)data[k] * s, (int8_t)data[k + 1] * s};
    const nspp_status st = nspp_geom_polygon_validate(poly, got);
    if (st != NSPP_OK && st != NSPP_ERR_INVALID && st != NSPP_ERR_CAPACITY && st != NSPP_ERR_RANGE)
        fail("validate: undocumented status", st, got);
    if (got > NSPP_MAX_POLY_VERTICES && st != NSPP_ERR_CAPACITY)
        fail("validate: too many vertices accepted", st, got);
    if (got < 3 && st == NSPP_OK)
        fail("validate: fewer than 3 vertices accepted", st, got);
    if (st == NSPP_OK) {
        if (nspp_geom_polygon_area(poly, got) == 0.0f)
            fail("validated polygon has zero area", got, 0);
        for (int i = 0; i < got; i++)
            if (nspp_geom_point_in_polygon(poly, got, poly[i]) != -1)
                fail("vertex not on the boundary", i, nspp_geom_point_in_polygon(poly, got, poly[i]));
        for (size_t q = k; q + 1 < size && q < k + 32; q += 2) {
            const nspp_point p = {(int8_t)data[q] * s, (int8_t)data[q + 1] * s};
            const int want = ref_pip(poly, got, p), have = nspp_geom_point_in_polygon(poly, got, p);
            if (want != have)
                fail("point_in_polygon differs from the winding number", want, have);
            const float dd = nspp_geom_dist_point_polygon(nspp_vec_of(p), poly, got);
            /* float distances: only where the coordinates are small (no rounding excuse) */
            if (s <= 37 && want != 0 && dd > 1e-2f)
                fail("distance to the region is not 0 inside", want, (long)dd);
            if (s <= 37 && want == 0 && !(dd > 0.0f))
                fail("distance to the region is not > 0 outside", want, (long)dd);
        }
    }
    /* Segment pairs from the rest (small scale: many touches and overlaps). */
    for (size_t q = 2; q + 7 < size; q += 8) {
        nspp_point p[4];
        for (int j = 0; j < 4; j++)
            p[j] = (nspp_point){(int8_t)data[q + 2 * (size_t)j] * s, (int8_t)data[q + 2 * (size_t)j + 1] * s};
        const int r = (int)nspp_geom_segments_intersect(p[0], p[1], p[2], p[3]);
        if (r != ref_isect(p[0], p[1], p[2], p[3]))
            fail("segments_intersect differs from the exact reference", r, ref_isect(p[0], p[1], p[2], p[3]));
        if (r != (int)nspp_geom_segments_intersect(p[2], p[3], p[0], p[1]) ||
            r != (int)nspp_geom_segments_intersect(p[1], p[0], p[2], p[3]) ||
            r != (int)nspp_geom_segments_intersect(p[0], p[1], p[3], p[2]))
            fail("segments_intersect not symmetric", r, 0);
    }
    return 0;
}
