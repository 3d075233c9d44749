#include "check.h"
#include <math.h>
#include <string.h>

#include <nspp/geom.h>

#define P(x, y) ((nspp_point){(x), (y)})
#define V(x, y) ((nspp_vec){(x), (y)})
#define COUNT(a) ((int)(sizeof(a) / sizeof((a)[0])))
#define PI_D 3.14159265358979323846

/* Small deterministic generator (fixed seed per test). */
static uint64_t rng_next(uint64_t *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return *s >> 33;
}
static int32_t rng_range(uint64_t *s, int32_t lo, int32_t hi)
{
    return (int32_t)(lo + (int64_t)(rng_next(s) % (uint64_t)((int64_t)hi - lo + 1)));
}

/* ------------------------------------------------------------------ orientation */

static void test_geom_orient_signs(void **state)
{
    (void)state;
    assert_true(nspp_geom_orient(P(0, 0), P(10, 0), P(5, 5)) > 0);
    assert_true(nspp_geom_orient(P(0, 0), P(10, 0), P(5, -5)) < 0);
    assert_int_equal(nspp_geom_orient(P(0, 0), P(10, 0), P(20, 0)), 0);
    assert_int_equal(nspp_geom_orient(P(0, 0), P(10, 0), P(5, 5)), 50);
}

static void test_geom_orient_exact_near_2_30(void **state)
{
    (void)state;
    const int32_t M = (int32_t)NSPP_GEOM_MAX_COORD;
    /* Extreme triangle: twice the area is exactly 2^62 in magnitude. */
    assert_true(nspp_geom_orient(P(-M, -M), P(M, -M), P(M, M)) == ((int64_t)1 << 62));
    assert_true(nspp_geom_orient(P(-M, -M), P(M, M), P(M, -M)) == -((int64_t)1 << 62));
    /* Nearly collinear points: the answer is +-1 or 0, which float or double lose. */
    const nspp_point a = P(-M, -M + 1), b = P(M, M);
    /* One lattice step above a, two 2^31-long vectors: orient = 2M exactly. */
    assert_true(nspp_geom_orient(a, b, P(-M, -M + 2)) == 2 * (int64_t)M);
    /* Exactly collinear far points (2, 1) direction: */
    const nspp_point q = P(-M, -M / 2), r = P(M, M / 2);
    assert_int_equal(nspp_geom_orient(q, r, P(0, 0)), 0);
    assert_true(nspp_geom_orient(q, r, P(0, 1)) > 0);
    assert_true(nspp_geom_orient(q, r, P(0, -1)) < 0);
    assert_true(nspp_geom_orient(q, r, P(2, 1)) == 0);
    assert_true(nspp_geom_orient(q, r, P(2, 2)) == 2 * (int64_t)M);
    /* Antisymmetry and cyclic symmetry on random large points. */
    uint64_t s = 42;
    for (int i = 0; i < 2000; i++) {
        const nspp_point u = P(rng_range(&s, -M, M), rng_range(&s, -M, M));
        const nspp_point v = P(rng_range(&s, -M, M), rng_range(&s, -M, M));
        const nspp_point w = P(rng_range(&s, -M, M), rng_range(&s, -M, M));
        const int64_t o = nspp_geom_orient(u, v, w);
        assert_true(nspp_geom_orient(v, w, u) == o);
        assert_true(nspp_geom_orient(v, u, w) == -o);
        /* Compare with an exact evaluation split into 31-bit halves (long double is not
         * wide enough on every host, so recompute the sign by a different formula). */
        const int64_t lhs = ((int64_t)v.x - u.x) * ((int64_t)w.y - u.y);
        const int64_t rhs = ((int64_t)v.y - u.y) * ((int64_t)w.x - u.x);
        assert_int_equal((o > 0) - (o < 0), (lhs > rhs) - (lhs < rhs));
    }
}

/* ------------------------------------------------------------------ intersections */

static void test_geom_intersect_proper(void **state)
{
    (void)state;
    assert_int_equal(nspp_geom_segments_intersect(P(0, 0), P(10, 10), P(0, 10), P(10, 0)), NSPP_ISECT_PROPER);
    /* Crossing at a non-lattice point. */
    assert_int_equal(nspp_geom_segments_intersect(P(0, 0), P(3, 1), P(1, 1), P(2, 0)), NSPP_ISECT_PROPER);
}

static void test_geom_intersect_t_touch(void **state)
{
    (void)state;
    /* Endpoint of cd in the interior of ab. */
    assert_int_equal(nspp_geom_segments_intersect(P(0, 0), P(10, 0), P(5, 0), P(5, 7)), NSPP_ISECT_TOUCH);
    assert_int_equal(nspp_geom_segments_intersect(P(5, 0), P(5, 7), P(0, 0), P(10, 0)), NSPP_ISECT_TOUCH);
    /* Just missing the T by one pixel. */
    assert_int_equal(nspp_geom_segments_intersect(P(0, 0), P(10, 0), P(5, 1), P(5, 7)), NSPP_ISECT_NONE);
}

static void test_geom_intersect_collinear(void **state)
{
    (void)state;
    /* Overlap */
    assert_int_equal(nspp_geom_segments_intersect(P(0, 0), P(10, 0), P(5, 0), P(15, 0)), NSPP_ISECT_TOUCH);
    /* Containment */
    assert_int_equal(nspp_geom_segments_intersect(P(0, 0), P(10, 10), P(2, 2), P(3, 3)), NSPP_ISECT_TOUCH);
    /* Touching end to end */
    assert_int_equal(nspp_geom_segments_intersect(P(0, 0), P(10, 0), P(10, 0), P(20, 0)), NSPP_ISECT_TOUCH);
    /* Disjoint on the same line */
    assert_int_equal(nspp_geom_segments_intersect(P(0, 0), P(10, 0), P(11, 0), P(20, 0)), NSPP_ISECT_NONE);
    assert_int_equal(nspp_geom_segments_intersect(P(0, 0), P(4, 4), P(5, 5), P(9, 9)), NSPP_ISECT_NONE);
    /* Parallel, not collinear */
    assert_int_equal(nspp_geom_segments_intersect(P(0, 0), P(10, 0), P(0, 1), P(10, 1)), NSPP_ISECT_NONE);
}

static void test_geom_intersect_shared_endpoint(void **state)
{
    (void)state;
    assert_int_equal(nspp_geom_segments_intersect(P(0, 0), P(10, 0), P(10, 0), P(10, 10)), NSPP_ISECT_TOUCH);
    assert_int_equal(nspp_geom_segments_intersect(P(0, 0), P(10, 0), P(0, 0), P(-3, 7)), NSPP_ISECT_TOUCH);
}

static void test_geom_intersect_degenerate_points(void **state)
{
    (void)state;
    assert_int_equal(nspp_geom_segments_intersect(P(3, 3), P(3, 3), P(0, 0), P(6, 6)), NSPP_ISECT_TOUCH);
    assert_int_equal(nspp_geom_segments_intersect(P(3, 4), P(3, 4), P(0, 0), P(6, 6)), NSPP_ISECT_NONE);
    assert_int_equal(nspp_geom_segments_intersect(P(3, 4), P(3, 4), P(3, 4), P(3, 4)), NSPP_ISECT_TOUCH);
    assert_int_equal(nspp_geom_segments_intersect(P(3, 4), P(3, 4), P(3, 5), P(3, 5)), NSPP_ISECT_NONE);
}

static void test_geom_intersect_symmetric_random(void **state)
{
    (void)state;
    uint64_t s = 7;
    for (int i = 0; i < 20000; i++) {
        const nspp_point a = P(rng_range(&s, 0, 6), rng_range(&s, 0, 6));
        const nspp_point b = P(rng_range(&s, 0, 6), rng_range(&s, 0, 6));
        const nspp_point c = P(rng_range(&s, 0, 6), rng_range(&s, 0, 6));
        const nspp_point d = P(rng_range(&s, 0, 6), rng_range(&s, 0, 6));
        const nspp_isect r = nspp_geom_segments_intersect(a, b, c, d);
        assert_int_equal(nspp_geom_segments_intersect(c, d, a, b), r);
        assert_int_equal(nspp_geom_segments_intersect(b, a, d, c), r);
        /* Oracle on a small lattice: sample the segments at rational steps of 1/24 and
         * compare exactly with integer arithmetic (scaled by 24 * 24). */
        int meet = 0;
        for (int t = 0; t <= 24 && !meet; t++) {
            /* point on ab at t/24, scaled by 24 */
            const int64_t px = (int64_t)a.x * (24 - t) + (int64_t)b.x * t;
            const int64_t py = (int64_t)a.y * (24 - t) + (int64_t)b.y * t;
            for (int u = 0; u <= 24; u++) {
                const int64_t qx = (int64_t)c.x * (24 - u) + (int64_t)d.x * u;
                const int64_t qy = (int64_t)c.y * (24 - u) + (int64_t)d.y * u;
                if (px == qx && py == qy) {
                    meet = 1;
                    break;
                }
            }
        }
        if (meet)
            assert_int_not_equal(r, NSPP_ISECT_NONE);
    }
}

/* ------------------------------------------------------------------ point in polygon */

/* U shape, counter-clockwise: opening at the top between x = 10 and x = 20. */
static const nspp_point U_SHAPE[] = {{0, 0}, {30, 0}, {30, 30}, {20, 30}, {20, 10}, {10, 10}, {10, 30}, {0, 30}};

static void test_geom_pip_concave_u(void **state)
{
    (void)state;
    const int n = COUNT(U_SHAPE);
    assert_int_equal(nspp_geom_point_in_polygon(U_SHAPE, n, P(5, 20)), 1);   /* left arm */
    assert_int_equal(nspp_geom_point_in_polygon(U_SHAPE, n, P(25, 20)), 1);  /* right arm */
    assert_int_equal(nspp_geom_point_in_polygon(U_SHAPE, n, P(15, 5)), 1);   /* base */
    assert_int_equal(nspp_geom_point_in_polygon(U_SHAPE, n, P(15, 20)), 0);  /* in the notch */
    assert_int_equal(nspp_geom_point_in_polygon(U_SHAPE, n, P(-1, 5)), 0);
    assert_int_equal(nspp_geom_point_in_polygon(U_SHAPE, n, P(35, 10)), 0);  /* ray through vertex row y = 10 */
    assert_int_equal(nspp_geom_point_in_polygon(U_SHAPE, n, P(5, 10)), 1);   /* same row, inside */
    assert_int_equal(nspp_geom_point_in_polygon(U_SHAPE, n, P(15, 30)), 0);  /* top row through 4 vertices */
    assert_int_equal(nspp_geom_point_in_polygon(U_SHAPE, n, P(-5, 30)), 0);
    assert_int_equal(nspp_geom_point_in_polygon(U_SHAPE, n, P(-5, 0)), 0);
}

static void test_geom_pip_boundary_and_vertices(void **state)
{
    (void)state;
    const int n = COUNT(U_SHAPE);
    for (int i = 0; i < n; i++) {
        assert_int_equal(nspp_geom_point_in_polygon(U_SHAPE, n, U_SHAPE[i]), -1);
        const nspp_point a = U_SHAPE[i], b = U_SHAPE[(i + 1) % n];
        const nspp_point mid = P((a.x + b.x) / 2, (a.y + b.y) / 2);
        assert_int_equal(nspp_geom_point_in_polygon(U_SHAPE, n, mid), -1);
    }
    assert_int_equal(nspp_geom_point_in_polygon(U_SHAPE, n, P(15, 10)), -1); /* notch floor */
    assert_int_equal(nspp_geom_point_in_polygon(U_SHAPE, n, P(10, 20)), -1); /* notch wall */
    /* Reversed winding gives the same answers. */
    nspp_point rev[COUNT(U_SHAPE)];
    for (int i = 0; i < n; i++)
        rev[i] = U_SHAPE[n - 1 - i];
    assert_int_equal(nspp_geom_point_in_polygon(rev, n, P(5, 20)), 1);
    assert_int_equal(nspp_geom_point_in_polygon(rev, n, P(15, 20)), 0);
    assert_int_equal(nspp_geom_point_in_polygon(rev, n, P(20, 20)), -1);
}

/* Star (10 vertices, concave) and lattice oracle: a point is inside iff the winding
 * number (computed independently by summing signed angles in double) is non-zero. */
static const nspp_point STAR[] = {{50, 0}, {62, 35}, {100, 38}, {70, 60}, {81, 98},
                                  {50, 75}, {19, 98}, {30, 60}, {0, 38}, {38, 35}};

static double winding(const nspp_point *poly, int n, double px, double py)
{
    double sum = 0.0;
    for (int i = 0; i < n; i++) {
        const nspp_point a = poly[i], b = poly[(i + 1) % n];
        const double a1 = atan2(a.y - py, a.x - px), a2 = atan2(b.y - py, b.x - px);
        double d = a2 - a1;
        while (d > PI_D)
            d -= 2 * PI_D;
        while (d < -PI_D)
            d += 2 * PI_D;
        sum += d;
    }
    return sum;
}

static void test_geom_pip_star_matches_winding_oracle(void **state)
{
    (void)state;
    const int n = COUNT(STAR);
    int inside = 0, boundary = 0;
    for (int y = -2; y <= 102; y++)
        for (int x = -2; x <= 102; x++) {
            const int r = nspp_geom_point_in_polygon(STAR, n, P(x, y));
            int on = 0;
            for (int i = 0; i < n; i++) {
                const nspp_point a = STAR[i], b = STAR[(i + 1) % n];
                const long cr = (long)(b.x - a.x) * (y - a.y) - (long)(b.y - a.y) * (x - a.x);
                if (cr == 0 && x >= (a.x < b.x ? a.x : b.x) && x <= (a.x < b.x ? b.x : a.x) &&
                    y >= (a.y < b.y ? a.y : b.y) && y <= (a.y < b.y ? b.y : a.y))
                    on = 1;
            }
            if (on) {
                assert_int_equal(r, -1);
                boundary++;
                continue;
            }
            const int w = fabs(winding(STAR, n, x, y)) > PI_D;
            assert_int_equal(r, w);
            inside += w;
            /* Float variant agrees away from the boundary. */
            assert_int_equal(nspp_geom_point_in_polygon_f(STAR, n, V((float)x, (float)y)), w);
            /* (x + 1/4, y + 1/4) lies exactly on an edge for three points of this grid
             * (e.g. 11.25, 46.25): there neither answer is wrong and the winding oracle's
             * side depends on atan2's last bit (it differs on the Cortex-M4F), so they are
             * left out. 4 x the cross product is an exact integer. */
            int on_q = 0;
            for (int i = 0; i < n; i++) {
                const nspp_point a = STAR[i], b = STAR[(i + 1) % n];
                const long cr4 = (long)(b.x - a.x) * (4 * (y - a.y) + 1) - (long)(b.y - a.y) * (4 * (x - a.x) + 1);
                if (cr4 == 0 && 4 * x + 1 >= 4 * (a.x < b.x ? a.x : b.x) && 4 * x + 1 <= 4 * (a.x < b.x ? b.x : a.x))
                    on_q = 1;
            }
            if (!on_q)
                assert_int_equal(nspp_geom_point_in_polygon_f(STAR, n, V((float)x + 0.25f, (float)y + 0.25f)),
                                 fabs(winding(STAR, n, x + 0.25, y + 0.25)) > PI_D);
        }
    assert_true(inside > 2000);
    assert_true(boundary >= COUNT(STAR));
}

/* ------------------------------------------------------------------ distances */

static void test_geom_dist_point_segment_cases(void **state)
{
    (void)state;
    assert_float_equal(nspp_geom_dist_point_segment(V(5, 3), V(0, 0), V(10, 0)), 3.0f, 0.0f);  /* interior */
    assert_float_equal(nspp_geom_dist_point_segment(V(-3, 4), V(0, 0), V(10, 0)), 5.0f, 0.0f); /* before a */
    assert_float_equal(nspp_geom_dist_point_segment(V(13, 4), V(0, 0), V(10, 0)), 5.0f, 0.0f); /* past b */
    assert_float_equal(nspp_geom_dist_point_segment(V(3, 4), V(0, 0), V(0, 0)), 5.0f, 0.0f);   /* point */
    assert_float_equal(nspp_geom_dist_point_segment(V(1, 1), V(0, 0), V(2, 2)), 0.0f, 1e-6f);
    assert_float_equal(nspp_geom_dist_point_segment(V(0, 2), V(0, 0), V(2, 2)), sqrtf(2.0f), 1e-5f);
}

static void test_geom_dist_point_polygon_cases(void **state)
{
    (void)state;
    const int n = COUNT(U_SHAPE);
    assert_float_equal(nspp_geom_dist_point_polygon(V(5, 5), U_SHAPE, n), 0.0f, 0.0f);
    assert_float_equal(nspp_geom_dist_point_polygon(V(15, 20), U_SHAPE, n), 5.0f, 1e-5f); /* notch */
    assert_float_equal(nspp_geom_dist_point_polygon(V(15, 25), U_SHAPE, n), 5.0f, 1e-5f);
    assert_float_equal(nspp_geom_dist_point_polygon(V(-3, -4), U_SHAPE, n), 5.0f, 1e-5f);
    assert_float_equal(nspp_geom_dist_point_polygon(V(30, 15), U_SHAPE, n), 0.0f, 1e-6f);
}

static void test_geom_dist_segment_segment_cases(void **state)
{
    (void)state;
    assert_float_equal(nspp_geom_dist_segment_segment(V(0, 0), V(10, 10), V(0, 10), V(10, 0)), 0.0f, 0.0f);
    assert_float_equal(nspp_geom_dist_segment_segment(V(0, 0), V(10, 0), V(0, 3), V(10, 3)), 3.0f, 1e-6f);
    assert_float_equal(nspp_geom_dist_segment_segment(V(0, 0), V(10, 0), V(13, 4), V(20, 4)), 5.0f, 1e-5f);
    assert_float_equal(nspp_geom_dist_segment_segment(V(0, 0), V(10, 0), V(5, 2), V(5, 9)), 2.0f, 1e-6f);
    assert_float_equal(nspp_geom_dist_segment_segment(V(0, 0), V(10, 0), V(5, 0), V(5, 9)), 0.0f, 0.0f);
    /* Random cross-check against dense sampling in double. */
    uint64_t s = 11;
    for (int k = 0; k < 300; k++) {
        float c[8];
        for (int i = 0; i < 8; i++)
            c[i] = (float)rng_range(&s, -50, 50);
        const float d = nspp_geom_dist_segment_segment(V(c[0], c[1]), V(c[2], c[3]), V(c[4], c[5]), V(c[6], c[7]));
        double best = 1e300;
        for (int i = 0; i <= 400; i++) {
            const double t = i / 400.0;
            const double px = c[0] + t * (c[2] - c[0]), py = c[1] + t * (c[3] - c[1]);
            const double ux = c[6] - c[4], uy = c[7] - c[5];
            const double l2 = ux * ux + uy * uy;
            double u = l2 > 0 ? ((px - c[4]) * ux + (py - c[5]) * uy) / l2 : 0;
            u = u < 0 ? 0 : (u > 1 ? 1 : u);
            const double dx = px - (c[4] + u * ux), dy = py - (c[5] + u * uy);
            const double dd = sqrt(dx * dx + dy * dy);
            if (dd < best)
                best = dd;
        }
        /* Sampling over-estimates by at most half a step times the segment length. */
        const double step = hypot(c[2] - c[0], c[3] - c[1]) / 400.0;
        assert_true(d <= best + 1e-3);
        assert_true(d >= best - step - 1e-3);
    }
}

/* ------------------------------------------------------------------ area and validation */

static void test_geom_area_signed(void **state)
{
    (void)state;
    const nspp_point sq[] = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
    assert_float_equal(nspp_geom_polygon_area(sq, 4), 100.0f, 0.0f);
    const nspp_point sqr[] = {{0, 10}, {10, 10}, {10, 0}, {0, 0}};
    assert_float_equal(nspp_geom_polygon_area(sqr, 4), -100.0f, 0.0f);
    assert_float_equal(nspp_geom_polygon_area(U_SHAPE, COUNT(U_SHAPE)), 900.0f - 200.0f, 0.0f);
    assert_float_equal(nspp_geom_polygon_area(sq, 2), 0.0f, 0.0f);
    /* Largest square: area 2^62 (twice area 2^63 needs the wide accumulator). */
    const int32_t M = (int32_t)NSPP_GEOM_MAX_COORD;
    const nspp_point big[] = {{-M, -M}, {M, -M}, {M, M}, {-M, M}};
    assert_float_equal(nspp_geom_polygon_area(big, 4), 4.0f * (float)M * (float)M, 1e12f);
    assert_int_equal(nspp_geom_polygon_validate(big, 4), NSPP_OK);
}

static void test_geom_validate_ok(void **state)
{
    (void)state;
    assert_int_equal(nspp_geom_polygon_validate(U_SHAPE, COUNT(U_SHAPE)), NSPP_OK);
    assert_int_equal(nspp_geom_polygon_validate(STAR, COUNT(STAR)), NSPP_OK);
    const nspp_point tri[] = {{0, 0}, {5, 0}, {0, 5}};
    assert_int_equal(nspp_geom_polygon_validate(tri, 3), NSPP_OK);
    /* Collinear vertex in the middle of an edge (straight angle) is fine. */
    const nspp_point sq5[] = {{0, 0}, {5, 0}, {10, 0}, {10, 10}, {0, 10}};
    assert_int_equal(nspp_geom_polygon_validate(sq5, 5), NSPP_OK);
}

static void test_geom_validate_bow_tie(void **state)
{
    (void)state;
    const nspp_point bow[] = {{0, 0}, {10, 10}, {10, 0}, {0, 10}};
    assert_int_equal(nspp_geom_polygon_validate(bow, 4), NSPP_ERR_INVALID);
    /* Figure eight with a net zero area as well. */
    const nspp_point eight[] = {{0, 0}, {10, 10}, {0, 10}, {10, 0}};
    assert_int_equal(nspp_geom_polygon_validate(eight, 4), NSPP_ERR_INVALID);
}

static void test_geom_validate_touching_and_spikes(void **state)
{
    (void)state;
    /* A vertex touching a non-adjacent edge. */
    const nspp_point pinch[] = {{0, 0}, {10, 0}, {10, 10}, {5, 0}, {0, 10}};
    assert_int_equal(nspp_geom_polygon_validate(pinch, 5), NSPP_ERR_INVALID);
    /* Spike folding back on its own edge (adjacent overlap). */
    const nspp_point spike[] = {{0, 0}, {10, 0}, {10, 10}, {10, 5}, {0, 10}};
    assert_int_equal(nspp_geom_polygon_validate(spike, 5), NSPP_ERR_INVALID);
    /* Duplicate consecutive vertex. */
    const nspp_point dup[] = {{0, 0}, {10, 0}, {10, 0}, {0, 10}};
    assert_int_equal(nspp_geom_polygon_validate(dup, 4), NSPP_ERR_INVALID);
}

static void test_geom_validate_zero_area(void **state)
{
    (void)state;
    const nspp_point line[] = {{0, 0}, {5, 5}, {10, 10}};
    assert_int_equal(nspp_geom_polygon_validate(line, 3), NSPP_ERR_INVALID);
    const nspp_point flat[] = {{0, 0}, {10, 0}, {20, 0}, {5, 0}};
    assert_int_equal(nspp_geom_polygon_validate(flat, 4), NSPP_ERR_INVALID);
}

static void test_geom_validate_two_vertices(void **state)
{
    (void)state;
    const nspp_point two[] = {{0, 0}, {10, 0}};
    assert_int_equal(nspp_geom_polygon_validate(two, 2), NSPP_ERR_INVALID);
    assert_int_equal(nspp_geom_polygon_validate(two, 0), NSPP_ERR_INVALID);
    assert_int_equal(nspp_geom_polygon_validate(two, -1), NSPP_ERR_INVALID);
}

/* Regular polygon with n vertices on a circle of radius 10^6 (convex and simple). */
static void regular(nspp_point *p, int n)
{
    for (int i = 0; i < n; i++) {
        const double a = 2.0 * PI_D * i / n;
        p[i] = P((int32_t)lround(1e6 * cos(a)), (int32_t)lround(1e6 * sin(a)));
    }
}

static void test_geom_validate_capacity(void **state)
{
    (void)state;
    static nspp_point p[NSPP_MAX_POLY_VERTICES + 1];
    regular(p, NSPP_MAX_POLY_VERTICES);
    assert_int_equal(nspp_geom_polygon_validate(p, NSPP_MAX_POLY_VERTICES), NSPP_OK);
    regular(p, NSPP_MAX_POLY_VERTICES + 1);
    assert_int_equal(nspp_geom_polygon_validate(p, NSPP_MAX_POLY_VERTICES + 1), NSPP_ERR_CAPACITY);
}

static void test_geom_validate_range(void **state)
{
    (void)state;
    const int32_t M = (int32_t)NSPP_GEOM_MAX_COORD;
    const nspp_point ok[] = {{-M, -M}, {M, -M}, {0, M}};
    assert_int_equal(nspp_geom_polygon_validate(ok, 3), NSPP_OK);
    const nspp_point over[] = {{-M, -M}, {M + 1, -M}, {0, M}};
    assert_int_equal(nspp_geom_polygon_validate(over, 3), NSPP_ERR_RANGE);
    const nspp_point under[] = {{-M, -M - 1}, {M, -M}, {0, M}};
    assert_int_equal(nspp_geom_polygon_validate(under, 3), NSPP_ERR_RANGE);
}

static void test_geom_null_polygon_asserts(void **state)
{
    (void)state;
    expect_assert_failure(nspp_geom_polygon_validate(NULL, 3));
    expect_assert_failure(nspp_geom_point_in_polygon(NULL, 3, P(0, 0)));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_geom_orient_signs),
        cmocka_unit_test(test_geom_orient_exact_near_2_30),
        cmocka_unit_test(test_geom_intersect_proper),
        cmocka_unit_test(test_geom_intersect_t_touch),
        cmocka_unit_test(test_geom_intersect_collinear),
        cmocka_unit_test(test_geom_intersect_shared_endpoint),
        cmocka_unit_test(test_geom_intersect_degenerate_points),
        cmocka_unit_test(test_geom_intersect_symmetric_random),
        cmocka_unit_test(test_geom_pip_concave_u),
        cmocka_unit_test(test_geom_pip_boundary_and_vertices),
        cmocka_unit_test(test_geom_pip_star_matches_winding_oracle),
        cmocka_unit_test(test_geom_dist_point_segment_cases),
        cmocka_unit_test(test_geom_dist_point_polygon_cases),
        cmocka_unit_test(test_geom_dist_segment_segment_cases),
        cmocka_unit_test(test_geom_area_signed),
        cmocka_unit_test(test_geom_validate_ok),
        cmocka_unit_test(test_geom_validate_bow_tie),
        cmocka_unit_test(test_geom_validate_touching_and_spikes),
        cmocka_unit_test(test_geom_validate_zero_area),
        cmocka_unit_test(test_geom_validate_two_vertices),
        cmocka_unit_test(test_geom_validate_capacity),
        cmocka_unit_test(test_geom_validate_range),
        cmocka_unit_test(test_geom_null_polygon_asserts),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
