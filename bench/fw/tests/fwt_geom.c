/* Cortex-M4F port of the core geom tests: exact predicates (64-bit products on a 32-bit
 * core), point-in-polygon against a winding-number oracle, float distances, validation. */
#include <nspp/geom.h>

#include "fw_test.h"

static nspp_point P(int32_t x, int32_t y)
{
    nspp_point p = {x, y};
    return p;
}

static nspp_vec V(float x, float y)
{
    nspp_vec v = {x, y};
    return v;
}

static void test_geom_orient_signs(void)
{
    FW_CHECK(nspp_geom_orient(P(0, 0), P(10, 0), P(5, 5)) > 0);
    FW_CHECK(nspp_geom_orient(P(0, 0), P(10, 0), P(5, -5)) < 0);
    FW_CHECK_EQ(nspp_geom_orient(P(0, 0), P(10, 0), P(20, 0)), 0);
    FW_CHECK_EQ(nspp_geom_orient(P(0, 0), P(4, 0), P(0, 3)), 12);
}

static void test_geom_orient_exact_near_2_30(void)
{
    /* Products near 2^61: a float or 32-bit implementation gets these wrong. */
    const int32_t m = (int32_t)NSPP_GEOM_MAX_COORD;
    FW_CHECK_EQ(nspp_geom_orient(P(-m, -m), P(m, m), P(m - 1, m)), (int64_t)2 * m);
    FW_CHECK_EQ(nspp_geom_orient(P(-m, -m), P(m, m), P(m, m - 1)), -(int64_t)2 * m);
    FW_CHECK_EQ(nspp_geom_orient(P(-m, -m), P(m, m), P(0, 0)), 0);
    FW_CHECK_EQ(nspp_geom_orient(P(-m, -m), P(m, m), P(3, 3)), 0);
}

static void test_geom_intersect_classes(void)
{
    FW_CHECK_EQ(nspp_geom_segments_intersect(P(0, 0), P(10, 10), P(0, 10), P(10, 0)), NSPP_ISECT_PROPER);
    FW_CHECK_EQ(nspp_geom_segments_intersect(P(0, 0), P(10, 0), P(5, 0), P(5, 7)), NSPP_ISECT_TOUCH);
    FW_CHECK_EQ(nspp_geom_segments_intersect(P(0, 0), P(10, 0), P(5, 0), P(15, 0)), NSPP_ISECT_TOUCH);
    FW_CHECK_EQ(nspp_geom_segments_intersect(P(0, 0), P(10, 0), P(11, 0), P(15, 0)), NSPP_ISECT_NONE);
    FW_CHECK_EQ(nspp_geom_segments_intersect(P(0, 0), P(10, 0), P(10, 0), P(10, 9)), NSPP_ISECT_TOUCH);
    FW_CHECK_EQ(nspp_geom_segments_intersect(P(0, 0), P(10, 0), P(0, 1), P(10, 1)), NSPP_ISECT_NONE);
    /* A degenerate segment is a point. */
    FW_CHECK_EQ(nspp_geom_segments_intersect(P(3, 0), P(3, 0), P(0, 0), P(10, 0)), NSPP_ISECT_TOUCH);
    FW_CHECK_EQ(nspp_geom_segments_intersect(P(3, 1), P(3, 1), P(0, 0), P(10, 0)), NSPP_ISECT_NONE);
}

static void test_geom_intersect_symmetric_random(void)
{
    fw_rng r = {12345u};
    for (int i = 0; i < 300; i++) {
        nspp_point a = P(fw_rand_range(&r, -8, 8), fw_rand_range(&r, -8, 8));
        nspp_point b = P(fw_rand_range(&r, -8, 8), fw_rand_range(&r, -8, 8));
        nspp_point c = P(fw_rand_range(&r, -8, 8), fw_rand_range(&r, -8, 8));
        nspp_point d = P(fw_rand_range(&r, -8, 8), fw_rand_range(&r, -8, 8));
        nspp_isect k = nspp_geom_segments_intersect(a, b, c, d);
        FW_CHECK_EQ(nspp_geom_segments_intersect(c, d, a, b), k);
        FW_CHECK_EQ(nspp_geom_segments_intersect(b, a, d, c), k);
    }
}

/* A concave U, counter-clockwise: the notch x in (4, 6), y in (2, 10) is outside. */
static const nspp_point u_shape[8] = {{0, 0}, {10, 0}, {10, 10}, {6, 10}, {6, 2}, {4, 2}, {4, 10}, {0, 10}};

static void test_geom_pip_concave_u(void)
{
    FW_CHECK_EQ(nspp_geom_point_in_polygon(u_shape, 8, P(2, 5)), 1);
    FW_CHECK_EQ(nspp_geom_point_in_polygon(u_shape, 8, P(8, 5)), 1);
    FW_CHECK_EQ(nspp_geom_point_in_polygon(u_shape, 8, P(5, 5)), 0);
    FW_CHECK_EQ(nspp_geom_point_in_polygon(u_shape, 8, P(5, 1)), 1);
    FW_CHECK_EQ(nspp_geom_point_in_polygon(u_shape, 8, P(11, 5)), 0);
    FW_CHECK_EQ(nspp_geom_point_in_polygon(u_shape, 8, P(5, 2)), -1);
    FW_CHECK_EQ(nspp_geom_point_in_polygon(u_shape, 8, P(0, 0)), -1);
    FW_CHECK_EQ(nspp_geom_point_in_polygon(u_shape, 8, P(4, 7)), -1);
    FW_CHECK_EQ(nspp_geom_point_in_polygon_f(u_shape, 8, V(2.5f, 5.5f)), 1);
    FW_CHECK_EQ(nspp_geom_point_in_polygon_f(u_shape, 8, V(5.0f, 6.5f)), 0);
}

/* Oracle: twice the winding number by quadrant crossing, exact for points off the boundary. */
static int winding_inside(const nspp_point *poly, int n, nspp_point p)
{
    int wn = 0;
    for (int i = 0; i < n; i++) {
        nspp_point a = poly[i], b = poly[(i + 1) % n];
        if (a.y <= p.y) {
            if (b.y > p.y && nspp_geom_orient(a, b, p) > 0)
                wn++;
        } else if (b.y <= p.y && nspp_geom_orient(a, b, p) < 0) {
            wn--;
        }
    }
    return wn != 0;
}

static void test_geom_pip_matches_winding_oracle(void)
{
    fw_rng r = {777u};
    for (int i = 0; i < 400; i++) {
        nspp_point p = P(fw_rand_range(&r, -2, 12), fw_rand_range(&r, -2, 12));
        int got = nspp_geom_point_in_polygon(u_shape, 8, p);
        if (got == -1)
            continue;
        FW_CHECK_EQ(got, winding_inside(u_shape, 8, p));
    }
}

static void test_geom_distances(void)
{
    FW_CHECK_NEAR(nspp_geom_dist_point_segment(V(5, 3), V(0, 0), V(10, 0)), 3.0f, 1e-5f);
    FW_CHECK_NEAR(nspp_geom_dist_point_segment(V(13, 4), V(0, 0), V(10, 0)), 5.0f, 1e-5f);
    FW_CHECK_NEAR(nspp_geom_dist_point_segment(V(1, 1), V(1, 1), V(1, 1)), 0.0f, 1e-6f);
    FW_CHECK_NEAR(nspp_geom_dist_point_polygon(V(5, 5), u_shape, 8), 1.0f, 1e-5f);
    FW_CHECK_NEAR(nspp_geom_dist_point_polygon(V(2, 2), u_shape, 8), 0.0f, 1e-6f);
    FW_CHECK_NEAR(nspp_geom_dist_point_polygon(V(13, 14), u_shape, 8), 5.0f, 1e-4f);
    FW_CHECK_NEAR(nspp_geom_dist_segment_segment(V(0, 0), V(10, 0), V(0, 2), V(10, 2)), 2.0f, 1e-5f);
    FW_CHECK_NEAR(nspp_geom_dist_segment_segment(V(0, 0), V(10, 10), V(0, 10), V(10, 0)), 0.0f, 1e-5f);
    FW_CHECK_NEAR(nspp_geom_dist_segment_segment(V(0, 0), V(1, 0), V(4, 4), V(4, 9)), 5.0f, 1e-4f);
}

static void test_geom_area_signed(void)
{
    static const nspp_point sq[4] = {{0, 0}, {10, 0}, {10, 10}, {0, 10}};
    static const nspp_point sq_cw[4] = {{0, 0}, {0, 10}, {10, 10}, {10, 0}};
    FW_CHECK_NEAR(nspp_geom_polygon_area(sq, 4), 100.0f, 1e-3f);
    FW_CHECK_NEAR(nspp_geom_polygon_area(sq_cw, 4), -100.0f, 1e-3f);
    FW_CHECK_NEAR(nspp_geom_polygon_area(u_shape, 8), 100.0f - 16.0f, 1e-3f);
}

static void test_geom_validate_statuses(void)
{
    static const nspp_point bow[4] = {{0, 0}, {10, 10}, {10, 0}, {0, 10}};
    static const nspp_point flat[3] = {{0, 0}, {5, 0}, {10, 0}};
    static const nspp_point far[3] = {{0, 0}, {(int32_t)NSPP_GEOM_MAX_COORD + 1, 0}, {0, 10}};
    static nspp_point many[NSPP_MAX_POLY_VERTICES + 1];
    FW_CHECK_STATUS(nspp_geom_polygon_validate(u_shape, 8), NSPP_OK);
    FW_CHECK_STATUS(nspp_geom_polygon_validate(bow, 4), NSPP_ERR_INVALID);
    FW_CHECK_STATUS(nspp_geom_polygon_validate(flat, 3), NSPP_ERR_INVALID);
    FW_CHECK_STATUS(nspp_geom_polygon_validate(u_shape, 2), NSPP_ERR_INVALID);
    FW_CHECK_STATUS(nspp_geom_polygon_validate(far, 3), NSPP_ERR_RANGE);
    /* A convex polygon at exactly the capacity is fine; one more vertex is not. */
    for (int i = 0; i <= NSPP_MAX_POLY_VERTICES; i++) {
        /* Points on a parabola, closed by the first point: convex. */
        many[i] = P(i, i * i);
    }
    FW_CHECK_STATUS(nspp_geom_polygon_validate(many, NSPP_MAX_POLY_VERTICES), NSPP_OK);
    FW_CHECK_STATUS(nspp_geom_polygon_validate(many, NSPP_MAX_POLY_VERTICES + 1), NSPP_ERR_CAPACITY);
}

int main(void)
{
    static const fw_test tests[] = {
        FW_TEST(test_geom_orient_signs),
        FW_TEST(test_geom_orient_exact_near_2_30),
        FW_TEST(test_geom_intersect_classes),
        FW_TEST(test_geom_intersect_symmetric_random),
        FW_TEST(test_geom_pip_concave_u),
        FW_TEST(test_geom_pip_matches_winding_oracle),
        FW_TEST(test_geom_distances),
        FW_TEST(test_geom_area_signed),
        FW_TEST(test_geom_validate_statuses),
    };
    return fw_run("geom", tests, FW_COUNT(tests));
}
