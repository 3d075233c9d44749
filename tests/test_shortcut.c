#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include <nspp/shortcut.h>

/* The library's source once more with idle points revisited, under other names: the
 * reference tighten the skipping one must match point for point. */
#define nspp_shortcut_path ref_path_shortcut
#define nspp_shortcut_tighten ref_path_tighten
#define NSPP_TIGHTEN_SKIP_IDLE 0
#include "../src/shortcut.c"
#undef nspp_shortcut_path
#undef nspp_shortcut_tighten

/* Test predicate: a segment is free when it crosses none of the boxes (checked by
 * dense sampling in double, which is plenty for an oracle on these sizes). */
typedef struct boxes {
    int n;
    int b[8][4]; /* x0 y0 x1 y1 */
    int calls;
} boxes;

static bool in_box(const boxes *bx, double x, double y)
{
    for (int i = 0; i < bx->n; i++)
        if (x > bx->b[i][0] && x < bx->b[i][2] && y > bx->b[i][1] && y < bx->b[i][3])
            return true;
    return false;
}

static bool seg_free(void *ctx, nspp_point a, nspp_point b)
{
    boxes *bx = ctx;
    bx->calls++;
    for (int k = 0; k <= 400; k++) {
        double t = k / 400.0;
        if (in_box(bx, a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)))
            return false;
    }
    return true;
}

static bool never_free(void *ctx, nspp_point a, nspp_point b)
{
    (void)ctx; (void)a; (void)b;
    return false;
}

/* Free only between consecutive route points (x = 0, 10, 20, ...); counts the calls and
 * those asked about consecutive points. */
typedef struct chain {
    int calls, next_calls;
} chain;

static bool only_next_free(void *ctx, nspp_point a, nspp_point b)
{
    chain *c = ctx;
    c->calls++;
    const bool next = b.x - a.x == 10;
    c->next_calls += next;
    return next;
}

static int index_of(const nspp_point *pts, int n, nspp_point p, int from)
{
    for (int i = from; i < n; i++)
        if (pts[i].x == p.x && pts[i].y == p.y)
            return i;
    return -1;
}

/* Properties of Algorithm 1's output: an in-order subsequence with both ends, every
 * jump free, and no later route point visible beyond each jump (farthest check). */
/* A random walk from `start` in [0, 200]^2, steps of -back .. 40 - back in x and y, each
 * free among the boxes, its points distinct (so an oracle can locate each kept one): up
 * to max_n points (3000 tries). */
static int free_walk(boxes *bx, uint32_t *s, nspp_point start, int back, nspp_point *pts, int max_n)
{
    int n = 0;
    pts[n++] = start;
    for (int guard = 0; n < max_n && guard++ < 3000;) {
        *s = *s * 1103515245u + 12345u;
        const nspp_point cur = pts[n - 1];
        const nspp_point nx = {cur.x + (int)((*s >> 8) % 41) - back, cur.y + (int)((*s >> 16) % 41) - back};
        if (nx.x < 0 || nx.y < 0 || nx.x > 200 || nx.y > 200 || !seg_free(bx, cur, nx) || index_of(pts, n, nx, 0) >= 0)
            continue;
        pts[n++] = nx;
    }
    return n;
}

static void check_shortcut(const nspp_point *pts, int n, boxes *bx, const nspp_point *out, int m)
{
    assert_true(m >= 1);
    assert_int_equal(out[0].x, pts[0].x);
    assert_int_equal(out[m - 1].x, pts[n - 1].x);
    assert_int_equal(out[m - 1].y, pts[n - 1].y);
    int at = 0;
    for (int k = 1; k < m; k++) {
        int j = index_of(pts, n, out[k], at + 1);
        assert_true(j > at);
        assert_true(seg_free(bx, pts[at], pts[j]));
        for (int later = j + 1; later < n; later++)
            assert_false(seg_free(bx, pts[at], pts[later]));
        at = j;
    }
    assert_int_equal(at, n - 1);
}

static void test_shortcut_straight_route_collapses_to_two_points(void **state)
{
    (void)state;
    boxes bx = {0};
    nspp_point pts[5] = {{0, 0}, {10, 3}, {20, -2}, {30, 4}, {40, 0}};
    nspp_point out[5];
    int m = 0;
    assert_int_equal(nspp_shortcut_path(pts, NULL, 5, seg_free, &bx, out, 5, &m), NSPP_OK);
    assert_int_equal(m, 2);
    assert_int_equal(bx.calls, 1);
    check_shortcut(pts, 5, &bx, out, m);
}

/* The route's next point is kept when nothing farther is visible, free or not, so it is
 * never asked about: n points with only neighbours in sight cost (n-1)(n-2)/2 calls. */
static void test_shortcut_never_tests_the_next_point(void **state)
{
    (void)state;
    nspp_point pts[6] = {{0, 0}, {10, 5}, {20, 0}, {30, 5}, {40, 0}, {50, 5}};
    nspp_point out[6];
    chain c = {0, 0};
    int m = 0;
    assert_int_equal(nspp_shortcut_path(pts, NULL, 6, only_next_free, &c, out, 6, &m), NSPP_OK);
    assert_int_equal(m, 6);
    for (int k = 0; k < 6; k++)
        assert_int_equal(out[k].x, pts[k].x);
    assert_int_equal(c.next_calls, 0);
    assert_int_equal(c.calls, 5 * 4 / 2);
}

static void test_shortcut_keeps_corner_around_box(void **state)
{
    (void)state;
    boxes bx = {1, {{10, 10, 50, 50}}, 0};
    /* Route along the box's lower and right sides. */
    nspp_point pts[7] = {{0, 30}, {0, 5}, {5, 0}, {30, 0}, {55, 2}, {60, 30}, {60, 60}};
    nspp_point out[7];
    int m = 0;
    assert_int_equal(nspp_shortcut_path(pts, NULL, 7, seg_free, &bx, out, 7, &m), NSPP_OK);
    check_shortcut(pts, 7, &bx, out, m);
    assert_true(m >= 3 && m < 7);
}

static void test_shortcut_index_route_equals_point_route(void **state)
{
    (void)state;
    boxes bx = {1, {{10, 10, 50, 50}}, 0};
    nspp_point base[8] = {{99, 99}, {60, 60}, {0, 30}, {30, 0}, {0, 5}, {55, 2}, {5, 0}, {60, 30}};
    nspp_graph_index idx[7] = {2, 4, 6, 3, 5, 7, 1};
    nspp_point pts[7];
    for (int i = 0; i < 7; i++)
        pts[i] = base[idx[i]];
    nspp_point o1[7], o2[7];
    int m1 = 0, m2 = 0;
    assert_int_equal(nspp_shortcut_path(pts, NULL, 7, seg_free, &bx, o1, 7, &m1), NSPP_OK);
    assert_int_equal(nspp_shortcut_path(base, idx, 7, seg_free, &bx, o2, 7, &m2), NSPP_OK);
    assert_int_equal(m1, m2);
    assert_memory_equal(o1, o2, sizeof(nspp_point) * (size_t)m1);
}

static void test_shortcut_random_routes_hold_properties(void **state)
{
    (void)state;
    uint32_t s = 777u;
    for (int trial = 0; trial < 200; trial++) {
        boxes bx = {0};
        bx.n = 3;
        for (int i = 0; i < bx.n; i++) {
            s = s * 1103515245u + 12345u;
            int x = (int)((s >> 8) % 160), y = (int)((s >> 16) % 160);
            bx.b[i][0] = x; bx.b[i][1] = y; bx.b[i][2] = x + 20; bx.b[i][3] = y + 20;
        }
        /* A random walk of free points with free consecutive segments. */
        nspp_point pts[30];
        nspp_point start = {0, 0};
        while (in_box(&bx, start.x, start.y))
            start.x++;
        const int n = free_walk(&bx, &s, start, 20, pts, 30);
        nspp_point out[30];
        int m = 0;
        assert_int_equal(nspp_shortcut_path(pts, NULL, n, seg_free, &bx, out, 30, &m), NSPP_OK);
        check_shortcut(pts, n, &bx, out, m);
    }
}

static void test_shortcut_blocked_predicate_keeps_every_point(void **state)
{
    (void)state;
    nspp_point pts[4] = {{0, 0}, {1, 0}, {2, 0}, {3, 0}};
    nspp_point out[4];
    int m = 0;
    assert_int_equal(nspp_shortcut_path(pts, NULL, 4, never_free, NULL, out, 4, &m), NSPP_OK);
    assert_int_equal(m, 4);
    assert_memory_equal(out, pts, sizeof pts);
}

static void test_shortcut_capacity_exact_fit_and_one_over(void **state)
{
    (void)state;
    nspp_point pts[4] = {{0, 0}, {1, 0}, {2, 0}, {3, 0}};
    nspp_point out[4];
    int m = 9;
    assert_int_equal(nspp_shortcut_path(pts, NULL, 4, never_free, NULL, out, 4, &m), NSPP_OK);
    assert_int_equal(m, 4);
    assert_int_equal(nspp_shortcut_path(pts, NULL, 4, never_free, NULL, out, 3, &m), NSPP_ERR_CAPACITY);
    assert_int_equal(m, 0);
    assert_int_equal(nspp_shortcut_path(pts, NULL, 1, never_free, NULL, out, 1, &m), NSPP_OK);
    assert_int_equal(m, 1);
}

static void test_shortcut_empty_route_is_invalid(void **state)
{
    (void)state;
    nspp_point pts[1] = {{0, 0}};
    nspp_point out[1];
    int m = 3;
    assert_int_equal(nspp_shortcut_path(pts, NULL, 0, never_free, NULL, out, 1, &m), NSPP_ERR_INVALID);
    assert_int_equal(m, 0);
}

static double len_of(const nspp_point *p, int n)
{
    double s = 0;
    for (int i = 0; i + 1 < n; i++)
        s += sqrt((double)(p[i + 1].x - p[i].x) * (p[i + 1].x - p[i].x) + (double)(p[i + 1].y - p[i].y) * (p[i + 1].y - p[i].y));
    return s;
}

static void test_shortcut_tighten_shortens_and_stays_free(void **state)
{
    (void)state;
    uint32_t s = 4242u;
    int improved = 0;
    for (int trial = 0; trial < 100; trial++) {
        boxes bx = {0};
        bx.n = 4;
        for (int i = 0; i < bx.n; i++) {
            s = s * 1103515245u + 12345u;
            int x = 20 + (int)((s >> 8) % 140), y = 20 + (int)((s >> 16) % 140);
            bx.b[i][0] = x; bx.b[i][1] = y; bx.b[i][2] = x + 25; bx.b[i][3] = y + 25;
        }
        /* A free random walk, shortened by Algorithm 1, then tightened. */
        nspp_point pts[40];
        const int n = free_walk(&bx, &s, (nspp_point){0, 0}, 12, pts, 25);
        nspp_point out[40];
        int m = 0;
        assert_int_equal(nspp_shortcut_path(pts, NULL, n, seg_free, &bx, out, 40, &m), NSPP_OK);
        const double before = len_of(out, m);
        const nspp_point first = out[0], last = out[m - 1];
        const int max = m + 6;
        nspp_shortcut_tighten(out, &m, max, seg_free, &bx, 4, 5);
        assert_true(m >= 2 && m <= max);
        assert_true(len_of(out, m) <= before + 1e-9);
        if (len_of(out, m) < before - 0.5)
            improved++;
        assert_memory_equal(&out[0], &first, sizeof first);
        assert_memory_equal(&out[m - 1], &last, sizeof last);
        for (int i = 0; i + 1 < m; i++)
            assert_true(seg_free(&bx, out[i], out[i + 1]));
    }
    assert_true(improved > 10);
}

/* Free outside one disc (dense sampling, as for the boxes): pulls against a curved
 * obstacle move points a little in each sweep, so neighbours keep changing. */
typedef struct disc {
    double cx, cy, r;
    int calls;
} disc;

static bool disc_free(void *ctx, nspp_point a, nspp_point b)
{
    disc *d = ctx;
    d->calls++;
    for (int k = 0; k <= 400; k++) {
        const double t = k / 400.0, x = a.x + t * (b.x - a.x) - d->cx, y = a.y + t * (b.y - a.y) - d->cy;
        if (x * x + y * y < d->r * d->r)
            return false;
    }
    return true;
}

/* One tighten with the skip and one without on copies of pts: the same path; returns
 * the tests made with the skip (*ref_calls: without). */
static int tighten_both(const nspp_point *pts, int n, int max, nspp_shortcut_free_fn f, void *ctx, int *calls_field,
                        int passes, int steps, int *ref_calls)
{
    nspp_point a[40], b[40];
    memcpy(a, pts, (size_t)n * sizeof a[0]);
    memcpy(b, pts, (size_t)n * sizeof b[0]);
    int ma = n, mb = n;
    *calls_field = 0;
    nspp_shortcut_tighten(a, &ma, max, f, ctx, passes, steps);
    const int got = *calls_field;
    *calls_field = 0;
    ref_path_tighten(b, &mb, max, f, ctx, passes, steps);
    *ref_calls = *calls_field;
    assert_int_equal(ma, mb);
    assert_memory_equal(a, b, (size_t)ma * sizeof a[0]);
    assert_true(got <= *ref_calls);
    return got;
}

/* Skipping a point whose neighbours and itself are as they were at a visit that did
 * nothing saves tests and never changes the result. */
static void test_shortcut_tighten_skips_idle_points_only(void **state)
{
    (void)state;
    uint32_t s = 777u;
    long calls = 0, ref_calls = 0;
    for (int trial = 0; trial < 400; trial++) {
        boxes bx = {0};
        bx.n = 3 + trial % 6;
        for (int i = 0; i < bx.n; i++) {
            s = s * 1103515245u + 12345u;
            int x = 20 + (int)((s >> 8) % 140), y = 20 + (int)((s >> 16) % 140);
            bx.b[i][0] = x; bx.b[i][1] = y; bx.b[i][2] = x + 15 + (int)((s >> 4) % 20); bx.b[i][3] = y + 15 + (int)((s >> 24) % 20);
        }
        nspp_point pts[40];
        const int n = free_walk(&bx, &s, (nspp_point){0, 0}, 12, pts, 20);
        /* Half of them shortened by Algorithm 1 first, half tightened as walked (more
         * slack: points move, vanish and split over several sweeps). */
        nspp_point a[40];
        int m = n;
        if (trial % 2 == 0)
            assert_int_equal(nspp_shortcut_path(pts, NULL, n, seg_free, &bx, a, 40, &m), NSPP_OK);
        else
            memcpy(a, pts, sizeof a);
        int ref = 0;
        calls += tighten_both(a, m, m + trial % 7, seg_free, &bx, &bx.calls, 2 + trial % 6, 2 + trial % 5, &ref);
        ref_calls += ref;
    }
    /* Arcs of points round a disc, pulled onto it over several sweeps. */
    for (int trial = 0; trial < 300; trial++) {
        disc d = {100.0, 100.0, 30.0 + trial % 40, 0};
        nspp_point pts[40];
        const int n = 4 + trial % 20;
        for (int i = 0; i < n; i++) {
            s = s * 1103515245u + 12345u;
            const double t = 3.14159265358979 * i / (n - 1), rr = d.r + 8.0 + (double)((s >> 8) % 30);
            pts[i] = (nspp_point){(int)lround(d.cx - rr * cos(t)), (int)lround(d.cy + rr * sin(t))};
        }
        bool ok = true;
        for (int i = 0; i + 1 < n && ok; i++)
            ok = disc_free(&d, pts[i], pts[i + 1]) && index_of(pts, i, pts[i + 1], 0) < 0;
        if (!ok)
            continue;
        int ref = 0;
        calls += tighten_both(pts, n, n + trial % 9, disc_free, &d, &d.calls, 2 + trial % 7, 2 + trial % 6, &ref);
        ref_calls += ref;
    }
    print_message("tighten: %ld tests, %ld when idle points are revisited\n", calls, ref_calls);
    assert_true(calls < ref_calls);
}

static void test_shortcut_tighten_wraps_two_corners(void **state)
{
    (void)state;
    /* A box (80..120) x (-50..50) between the ends: the shortest way over it bends at
     * both top corners; one far waypoint must become two near (80, 50) and (120, 50). */
    boxes bx = {1, {{80, -50, 120, 50}}, 0};
    nspp_point path[8] = {{0, 0}, {100, 150}, {200, 0}};
    int m = 3;
    assert_true(seg_free(&bx, path[0], path[1]) && seg_free(&bx, path[1], path[2]));
    const double best = 2 * sqrt(80.0 * 80.0 + 50.0 * 50.0) + 40.0;
    nspp_shortcut_tighten(path, &m, 8, seg_free, &bx, 6, 6);
    for (int i = 0; i + 1 < m; i++)
        assert_true(seg_free(&bx, path[i], path[i + 1]));
    assert_true(m >= 4);
    assert_true(len_of(path, m) < best * 1.02);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_shortcut_straight_route_collapses_to_two_points),
        cmocka_unit_test(test_shortcut_never_tests_the_next_point),
        cmocka_unit_test(test_shortcut_keeps_corner_around_box),
        cmocka_unit_test(test_shortcut_index_route_equals_point_route),
        cmocka_unit_test(test_shortcut_random_routes_hold_properties),
        cmocka_unit_test(test_shortcut_blocked_predicate_keeps_every_point),
        cmocka_unit_test(test_shortcut_capacity_exact_fit_and_one_over),
        cmocka_unit_test(test_shortcut_empty_route_is_invalid),
        cmocka_unit_test(test_shortcut_tighten_shortens_and_stays_free),
        cmocka_unit_test(test_shortcut_tighten_skips_idle_points_only),
        cmocka_unit_test(test_shortcut_tighten_wraps_two_corners),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
