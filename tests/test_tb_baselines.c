/* Baseline controllers (testbed/baselines.c) on unicycle kinematics, no physics:
 * head-on pairs and circles, the symmetry breaker, and ORCA's linear program. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <string.h>

#include "baselines.h"

#define TICK 0.038f
#define SPEED 100.0f
#define RADIUS 20.0f

typedef struct sim_result {
    bool all_arrived;
    int ticks;
    float min_gap;     /* smallest centre distance minus sum of radii, px */
    float len[NSPP_MAX_ROBOTS];
} sim_result;

/* n robots on a circle of radius R around (440, 440), each going to the antipode,
 * heading at it (paper §4.2); integrate v, w exactly per tick (unicycle). */
static sim_result simulate(tb_method m, int n, float R, int max_ticks, float angle0)
{
    tb_agent ag[NSPP_MAX_ROBOTS];
    nspp_wheels w[NSPP_MAX_ROBOTS];
    tb_baseline_state st;
    sim_result res;
    memset(&res, 0, sizeof res);
    memset(ag, 0, sizeof ag);
    for (int i = 0; i < n; i++) {
        float a = angle0 + 2.0f * NSPP_PI * (float)i / (float)n;
        ag[i].pos = (nspp_vec){440.0f + R * cosf(a), 440.0f + R * sinf(a)};
        ag[i].goal = (nspp_vec){440.0f - R * cosf(a), 440.0f - R * sinf(a)};
        ag[i].heading_rad = atan2f(ag[i].goal.y - ag[i].pos.y, ag[i].goal.x - ag[i].pos.x);
        ag[i].radius_px = RADIUS;
        ag[i].speed_px_s = SPEED;
        ag[i].priority = i + 1;
    }
    tb_baseline_reset(&st, n);
    res.min_gap = 1e30f;
    int t;
    for (t = 0; t < max_ticks; t++) {
        tb_baseline_step(m, &st, ag, n, TICK, w);
        bool all = true;
        for (int i = 0; i < n; i++) {
            float vmax = fmaxf(fabsf(w[i].vl), fabsf(w[i].vr));
            assert_true(vmax <= SPEED * 1.001f); /* wheel limit */
            float v = 0.5f * (w[i].vr + w[i].vl);
            float om = (w[i].vr - w[i].vl) / (2.0f * RADIUS);
            nspp_vec p0 = ag[i].pos;
            ag[i].pos.x += v * cosf(ag[i].heading_rad) * TICK;
            ag[i].pos.y += v * sinf(ag[i].heading_rad) * TICK;
            ag[i].heading_rad += om * TICK;
            ag[i].vel = (nspp_vec){(ag[i].pos.x - p0.x) / TICK, (ag[i].pos.y - p0.y) / TICK};
            res.len[i] += hypotf(ag[i].pos.x - p0.x, ag[i].pos.y - p0.y);
            if (!ag[i].arrived &&
                hypotf(ag[i].goal.x - ag[i].pos.x, ag[i].goal.y - ag[i].pos.y) < 2.0f) {
                ag[i].arrived = true;
                ag[i].vel = (nspp_vec){0, 0};
            }
            all &= ag[i].arrived;
        }
        for (int i = 0; i < n; i++)
            for (int j = i + 1; j < n; j++) {
                float g = hypotf(ag[i].pos.x - ag[j].pos.x, ag[i].pos.y - ag[j].pos.y) -
                          2.0f * RADIUS;
                res.min_gap = fminf(res.min_gap, g);
            }
        if (all)
            break;
    }
    tb_baseline_free(&st);
    res.ticks = t;
    res.all_arrived = true;
    for (int i = 0; i < n; i++)
        res.all_arrived &= ag[i].arrived;
    return res;
}

static void test_tb_baselines_method_names(void **state)
{
    (void)state;
    tb_method m;
    for (int i = 0; i < TB_METHOD_COUNT; i++) {
        assert_int_equal(tb_method_parse(tb_method_name((tb_method)i), &m), 0);
        assert_int_equal(m, i);
        assert_non_null(strstr(tb_method_label((tb_method)i), "20"));
    }
    assert_int_equal(tb_method_parse("rvo", &m), -1);
    assert_non_null(strstr(tb_method_label(TB_METHOD_SDA), "reconstruction"));
    assert_non_null(strstr(tb_method_label(TB_METHOD_ROA), "reconstruction"));
}

/* Straight run without anybody else: every method takes the straight line. */
static void test_tb_baselines_single_robot_goes_straight(void **state)
{
    (void)state;
    for (int m = TB_METHOD_SDA; m < TB_METHOD_COUNT; m++) {
        sim_result r = simulate((tb_method)m, 1, 260.0f, 2000, 0.0f);
        assert_true(r.all_arrived);
        assert_true(r.len[0] < 520.0f + 3.0f);
    }
}

static void check_circle(tb_method m, int n, float min_gap_allowed, float max_len)
{
    sim_result r = simulate(m, n, 260.0f, 6000, 0.0f);
    print_message("%s n=%d: arrived=%d ticks=%d min_gap=%.2f len0=%.1f\n", tb_method_name(m), n,
                  r.all_arrived, r.ticks, (double)r.min_gap, (double)r.len[0]);
    assert_true(r.all_arrived);
    assert_true(r.min_gap >= min_gap_allowed);
    for (int i = 0; i < n; i++)
        assert_true(r.len[i] < max_len);
}

static void test_tb_baselines_head_on_pair(void **state)
{
    (void)state;
    check_circle(TB_METHOD_SDA, 2, 0.0f, 900.0f);
    check_circle(TB_METHOD_ROA, 2, 0.0f, 900.0f);
    check_circle(TB_METHOD_ORCA, 2, 0.0f, 900.0f);
}

static void test_tb_baselines_four_on_circle(void **state)
{
    (void)state;
    check_circle(TB_METHOD_SDA, 4, 0.0f, 1200.0f);
    check_circle(TB_METHOD_ROA, 4, 0.0f, 1200.0f);
    check_circle(TB_METHOD_ORCA, 4, 0.0f, 1200.0f);
}

static void test_tb_baselines_eight_on_circle(void **state)
{
    (void)state;
    check_circle(TB_METHOD_ORCA, 8, 0.0f, 1600.0f);
    /* SDA keeps the centre distance >= the sum of the radii with eight robots (its
     * tangents are checked against every safety circle; it stops when none is free). */
    check_circle(TB_METHOD_SDA, 8, 0.0f, 1600.0f);
    check_circle(TB_METHOD_ROA, 8, 0.0f, 1600.0f);
}

/* ---- ORCA linear program */
static float viol(const tb_halfplane *h, nspp_vec v)
{
    return -((v.x - h->point.x) * h->normal.x + (v.y - h->point.y) * h->normal.y);
}

static void test_tb_baselines_orca_lp_feasible(void **state)
{
    (void)state;
    /* v.x >= 10, v.y <= 20, v.x + v.y <= 60 (normals point inside). */
    float s = sqrtf(0.5f);
    tb_halfplane h[3] = {
        {{10, 0}, {1, 0}},
        {{0, 20}, {0, -1}},
        {{30, 30}, {-s, -s}},
    };
    nspp_vec out;
    /* Preferred velocity inside: unchanged. */
    assert_int_equal(tb_orca_solve(h, 3, 100.0f, (nspp_vec){15, 5}, &out), 0);
    assert_float_equal(out.x, 15.0f, 1e-4f);
    assert_float_equal(out.y, 5.0f, 1e-4f);
    /* Preferred velocity far outside: the closest feasible point, on the boundary. */
    assert_int_equal(tb_orca_solve(h, 3, 100.0f, (nspp_vec){80, 80}, &out), 0);
    for (int i = 0; i < 3; i++)
        assert_true(viol(&h[i], out) <= 1e-3f);
    assert_float_equal(out.x, 40.0f, 1e-3f);
    assert_float_equal(out.y, 20.0f, 1e-3f);
    /* Speed circle binds: pref (-50, 0) -> closest feasible point is (10, 0). */
    assert_int_equal(tb_orca_solve(h, 3, 100.0f, (nspp_vec){-50, 0}, &out), 0);
    assert_float_equal(out.x, 10.0f, 1e-3f);
    assert_float_equal(out.y, 0.0f, 1e-3f);
    assert_int_equal(tb_orca_solve(h, 3, 12.0f, (nspp_vec){100, 100}, &out), 0);
    assert_true(hypotf(out.x, out.y) <= 12.0f + 1e-3f);
    for (int i = 0; i < 3; i++)
        assert_true(viol(&h[i], out) <= 1e-3f);
}

/* Brute force: many random constraint sets; whenever a grid point satisfies all of
 * them, the LP must report feasible and return a point satisfying all of them that is
 * no farther from pref than the best grid point. */
static void test_tb_baselines_orca_lp_random_oracle(void **state)
{
    (void)state;
    uint32_t seed = 12345u;
#define RND() ((seed = seed * 1664525u + 1013904223u), (float)(seed >> 8) / 16777216.0f)
    int feasible_cases = 0, infeasible_cases = 0;
    for (int trial = 0; trial < 300; trial++) {
        tb_halfplane h[6];
        int n = 1 + (int)(RND() * 6.0f);
        if (n > 6)
            n = 6;
        for (int i = 0; i < n; i++) {
            float a = RND() * 2.0f * NSPP_PI;
            h[i].normal = (nspp_vec){cosf(a), sinf(a)};
            h[i].point = (nspp_vec){(RND() - 0.5f) * 120.0f, (RND() - 0.5f) * 120.0f};
        }
        nspp_vec pref = {(RND() - 0.5f) * 200.0f, (RND() - 0.5f) * 200.0f};
        float vmax = 100.0f;
        float best = 1e30f, best_maxviol = 1e30f;
        for (int gx = -100; gx <= 100; gx += 2)
            for (int gy = -100; gy <= 100; gy += 2) {
                nspp_vec v = {(float)gx, (float)gy};
                if (hypotf(v.x, v.y) > vmax)
                    continue;
                float mv = 0.0f;
                for (int i = 0; i < n; i++)
                    mv = fmaxf(mv, viol(&h[i], v));
                best_maxviol = fminf(best_maxviol, mv);
                if (mv <= 0.0f)
                    best = fminf(best, hypotf(v.x - pref.x, v.y - pref.y));
            }
        nspp_vec out;
        int rc = tb_orca_solve(h, n, vmax, pref, &out);
        assert_true(hypotf(out.x, out.y) <= vmax + 1e-2f);
        float mv = 0.0f;
        for (int i = 0; i < n; i++)
            mv = fmaxf(mv, viol(&h[i], out));
        if (best < 1e29f) {
            feasible_cases++;
            assert_int_equal(rc, 0);
            assert_true(mv <= 1e-2f);
            assert_true(hypotf(out.x - pref.x, out.y - pref.y) <= best + 1e-2f);
        } else if (rc == 1) {
            infeasible_cases++;
            /* Fallback: the largest violation is about as small as the grid's best. */
            assert_true(mv <= best_maxviol + 2.0f);
        }
    }
    assert_true(feasible_cases > 30);
    assert_true(infeasible_cases > 10);
}

/* Half-planes built for two robots closing head-on forbid the head-on velocity and
 * allow the one that passes. */
static void test_tb_baselines_orca_halfplanes_head_on(void **state)
{
    (void)state;
    tb_agent ag[2];
    memset(ag, 0, sizeof ag);
    ag[0].pos = (nspp_vec){100, 100};
    ag[0].vel = (nspp_vec){100, 0};
    ag[1].pos = (nspp_vec){200, 100};
    ag[1].vel = (nspp_vec){-100, 0};
    for (int i = 0; i < 2; i++) {
        ag[i].radius_px = RADIUS;
        ag[i].speed_px_s = SPEED;
    }
    ag[0].goal = (nspp_vec){400, 100};
    ag[1].goal = (nspp_vec){-100, 100};
    tb_halfplane h[2];
    assert_int_equal(tb_orca_halfplanes(ag, 2, 0, TICK, h), 1);
    assert_true(viol(&h[0], ag[0].vel) > 0.0f);     /* current velocity not allowed */
    assert_true(viol(&h[0], (nspp_vec){0, 0}) <= 0.0f); /* stopping is */
    assert_float_equal(hypotf(h[0].normal.x, h[0].normal.y), 1.0f, 1e-4f);
    /* Parked robot: full responsibility (constraint point moved by u, not u/2). */
    tb_halfplane hs[2];
    ag[1].arrived = true;
    assert_int_equal(tb_orca_halfplanes(ag, 2, 0, TICK, hs), 1);
}

/* Perfectly symmetric head-on start: without the per-robot bias the reciprocal methods
 * would mirror each other; with it both arrive and pass. Also a rotated circle (the
 * symmetric case must not depend on axis alignment). */
static void test_tb_baselines_symmetry_breaker_no_deadlock(void **state)
{
    (void)state;
    for (int m = TB_METHOD_SDA; m < TB_METHOD_COUNT; m++)
        for (int k = 0; k < 3; k++) {
            sim_result r = simulate((tb_method)m, 2, 260.0f, 4000, 0.4f * (float)k);
            assert_true(r.all_arrived);
            assert_true(r.ticks < 4000);
        }
    for (int k = 0; k < 3; k++) {
        sim_result r = simulate(TB_METHOD_ORCA, 4, 260.0f, 6000, 0.3f * (float)k + 0.1f);
        assert_true(r.all_arrived);
        assert_true(r.min_gap >= 0.0f);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tb_baselines_method_names),
        cmocka_unit_test(test_tb_baselines_single_robot_goes_straight),
        cmocka_unit_test(test_tb_baselines_head_on_pair),
        cmocka_unit_test(test_tb_baselines_four_on_circle),
        cmocka_unit_test(test_tb_baselines_eight_on_circle),
        cmocka_unit_test(test_tb_baselines_orca_lp_feasible),
        cmocka_unit_test(test_tb_baselines_orca_lp_random_oracle),
        cmocka_unit_test(test_tb_baselines_orca_halfplanes_head_on),
        cmocka_unit_test(test_tb_baselines_symmetry_breaker_no_deadlock),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
