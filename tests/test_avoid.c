#include "check.h"
#include <math.h>

#include <nspp/avoid.h>

static nspp_avoid_agent A(float x, float y, float heading, int prio)
{
    nspp_avoid_agent a;
    a.pos.x = x;
    a.pos.y = y;
    a.heading_rad = heading;
    a.radius_px = 20.0f;
    a.priority = prio;
    return a;
}

/* Robot at distance d, angle g (degrees) off the heading of a robot at (100, 100) heading h. */
static nspp_avoid_agent at(float h, float d, float g_deg, int prio)
{
    const float g = g_deg * NSPP_PI / 180.0f;
    return A(100.0f + d * cosf(h + g), 100.0f + d * sinf(h + g), 0.0f, prio);
}

static void test_avoid_defaults_and_validation(void **state)
{
    (void)state;
    nspp_avoid_def d = nspp_avoid_def_default();
    assert_float_equal(d.sector_h, 4.5f, 0.0f);
    assert_float_equal(d.sector_deg, 45.0f, 0.0f);
    assert_false(d.paper_strict);
    assert_int_equal(nspp_avoid_def_validate(&d), NSPP_OK);
    d.sector_h = 4.0f;
    d.sector_deg = 30.0f;
    assert_int_equal(nspp_avoid_def_validate(&d), NSPP_OK);
    d.sector_h = 3.99f;
    assert_int_equal(nspp_avoid_def_validate(&d), NSPP_ERR_INVALID);
    d.sector_h = 4.5f;
    d.sector_deg = 29.9f;
    assert_int_equal(nspp_avoid_def_validate(&d), NSPP_ERR_INVALID);
    d.sector_deg = NAN;
    assert_int_equal(nspp_avoid_def_validate(&d), NSPP_ERR_INVALID);
    d.sector_deg = 45.0f;
    d.sector_h = NAN;
    assert_int_equal(nspp_avoid_def_validate(&d), NSPP_ERR_INVALID);
    d.sector_h = 4.5f;
    d.corridor_margin_px = -1.0f;
    assert_int_equal(nspp_avoid_def_validate(&d), NSPP_ERR_INVALID);
}

static void test_avoid_sector_radius_boundary(void **state)
{
    (void)state;
    nspp_avoid_def d = nspp_avoid_def_default();
    d.paper_strict = true;
    const float hs[] = {0.0f, 1.0f, -2.5f, NSPP_PI};
    for (int i = 0; i < 4; i++) {
        const nspp_avoid_agent self = A(100, 100, hs[i], 1);
        /* R_j = 4.5 * 20 = 90 px, centre distance. */
        nspp_avoid_agent o = at(hs[i], 89.9f, 0.0f, 2);
        assert_int_equal(nspp_avoid_classify(&d, &self, &o), NSPP_AVOID_SECTOR);
        o = at(hs[i], 90.1f, 0.0f, 2);
        assert_int_equal(nspp_avoid_classify(&d, &self, &o), NSPP_AVOID_NONE);
        o = at(hs[i], 89.9f, 44.5f, 2);
        assert_int_equal(nspp_avoid_classify(&d, &self, &o), NSPP_AVOID_SECTOR);
        o = at(hs[i], 89.9f, -44.5f, 2);
        assert_int_equal(nspp_avoid_classify(&d, &self, &o), NSPP_AVOID_SECTOR);
        /* Theta is the half-angle: just outside +-45 degrees is outside. */
        o = at(hs[i], 60.0f, 45.5f, 2);
        assert_int_equal(nspp_avoid_classify(&d, &self, &o), NSPP_AVOID_NONE);
        o = at(hs[i], 60.0f, -45.5f, 2);
        assert_int_equal(nspp_avoid_classify(&d, &self, &o), NSPP_AVOID_NONE);
        o = at(hs[i], 50.0f, 180.0f, 2);
        assert_int_equal(nspp_avoid_classify(&d, &self, &o), NSPP_AVOID_NONE);
    }
    /* A wider def moves the boundaries. */
    d.sector_h = 6.0f;
    d.sector_deg = 60.0f;
    const nspp_avoid_agent self = A(100, 100, 0.0f, 1);
    nspp_avoid_agent o = at(0.0f, 119.0f, 59.0f, 2);
    assert_int_equal(nspp_avoid_classify(&d, &self, &o), NSPP_AVOID_SECTOR);
    o = at(0.0f, 121.0f, 10.0f, 2);
    assert_int_equal(nspp_avoid_classify(&d, &self, &o), NSPP_AVOID_NONE);
}

static void test_avoid_corridor_catches_side_approach(void **state)
{
    (void)state;
    nspp_avoid_def d = nspp_avoid_def_default();
    const nspp_avoid_agent self = A(100, 100, 0.0f, 1);
    /* 50 px away, 53 degrees off: along 30, across 40 < 20 + 20 + 4. */
    nspp_avoid_agent o = A(130, 140, 0.0f, 2);
    assert_int_equal(nspp_avoid_classify(&d, &self, &o), NSPP_AVOID_CORRIDOR);
    o = A(130, 60, 0.0f, 2);
    assert_int_equal(nspp_avoid_classify(&d, &self, &o), NSPP_AVOID_CORRIDOR);
    /* Lateral boundary: 43.9 inside, 44.1 outside (along 20). */
    o = A(120, 143.9f, 0.0f, 2);
    assert_int_equal(nspp_avoid_classify(&d, &self, &o), NSPP_AVOID_CORRIDOR);
    o = A(120, 144.1f, 0.0f, 2);
    assert_int_equal(nspp_avoid_classify(&d, &self, &o), NSPP_AVOID_NONE);
    /* Beside but behind the centre: not in the corridor. */
    o = A(98, 140, 0.0f, 2);
    assert_int_equal(nspp_avoid_classify(&d, &self, &o), NSPP_AVOID_NONE);
    /* paper_strict drops the corridor. */
    d.paper_strict = true;
    o = A(130, 140, 0.0f, 2);
    assert_int_equal(nspp_avoid_classify(&d, &self, &o), NSPP_AVOID_NONE);
}

static void test_avoid_only_lower_priority_stops(void **state)
{
    (void)state;
    const nspp_avoid_def d = nspp_avoid_def_default();
    const nspp_avoid_agent self = A(100, 100, 0.0f, 2);
    nspp_avoid_agent others[3] = {A(150, 100, 0, 1), A(100, 100, 0, 2), A(400, 400, 0, 3)};
    int cause = 99;
    nspp_avoid_reason why = NSPP_AVOID_SECTOR;
    /* Higher robot 1 in front and an equal priority (self) do not stop robot 2. */
    assert_false(nspp_avoid_must_stop(&d, &self, others, 3, &cause, &why));
    assert_int_equal(cause, -1);
    assert_int_equal(why, NSPP_AVOID_NONE);
    /* Lower robot 3 moves in front: stop, caused by index 2. */
    others[2] = A(170, 100, 0, 3);
    assert_true(nspp_avoid_must_stop(&d, &self, others, 3, &cause, &why));
    assert_int_equal(cause, 2);
    assert_int_equal(why, NSPP_AVOID_SECTOR);
    /* The other way round robot 3 (self) is never stopped by robot 2. */
    const nspp_avoid_agent lower = A(100, 100, 0.0f, 3);
    nspp_avoid_agent higher[1] = {A(150, 100, 0, 2)};
    assert_false(nspp_avoid_must_stop(&d, &lower, higher, 1, NULL, NULL));
    assert_false(nspp_avoid_must_stop(&d, &lower, NULL, 0, NULL, NULL));
}

static void test_avoid_nearest_cause_reported(void **state)
{
    (void)state;
    const nspp_avoid_def d = nspp_avoid_def_default();
    const nspp_avoid_agent self = A(0, 0, NSPP_PI / 2, 1); /* heading +y */
    const nspp_avoid_agent others[4] = {A(0, 80, 0, 5), A(5, 60, 0, 4), A(0, -30, 0, 3), A(125, 0, 0, 2)};
    int cause;
    nspp_avoid_reason why;
    assert_true(nspp_avoid_must_stop(&d, &self, others, 4, &cause, &why));
    assert_int_equal(cause, 1);
    assert_int_equal(why, NSPP_AVOID_SECTOR);
}

static nspp_avoid_motion M(float x, float y, float vx, float vy, float r)
{
    nspp_avoid_motion m;
    m.pos.x = x;
    m.pos.y = y;
    m.vel.x = vx;
    m.vel.y = vy;
    m.radius_px = r;
    return m;
}

/* Smallest surface gap over [0, T], sampled densely (the oracle of the closed form). */
static float sampled_gap(const nspp_avoid_motion *a, float s, const nspp_avoid_motion *b, float T)
{
    float g = 1e30f;
    for (int i = 0; i <= 2000; i++) {
        const float t = T * (float)i / 2000.0f;
        const float dx = a->pos.x + s * a->vel.x * t - b->pos.x - b->vel.x * t;
        const float dy = a->pos.y + s * a->vel.y * t - b->pos.y - b->vel.y * t;
        g = fminf(g, sqrtf(dx * dx + dy * dy) - a->radius_px - b->radius_px);
    }
    return g;
}

/* Head-on to a standing disk: over T = 1 s at 100 px/s the gap shrinks by 100 s px. The
 * scale is the largest eighth that keeps clear_px, exactly at the boundary. */
static void test_avoid_speed_scale_boundary_head_on(void **state)
{
    (void)state;
    const nspp_avoid_motion me = M(0, 0, 100, 0, 20);
    const float clear = 3.0f;
    /* Gap now 140 px: full speed ends 40 px clear. */
    nspp_avoid_motion o = M(180, 0, 0, 0, 20);
    assert_float_equal(nspp_avoid_speed_scale(&me, &o, 1, 1.0f, clear), 1.0f, 0.0f);
    /* Full speed would end exactly clear_px short: allowed (>=). */
    o = M(40.0f + 100.0f + clear, 0, 0, 0, 20);
    assert_float_equal(nspp_avoid_speed_scale(&me, &o, 1, 1.0f, clear), 1.0f, 0.0f);
    /* A little closer: 7/8 is the fastest that stays clear. */
    o = M(40.0f + 100.0f + clear - 0.5f, 0, 0, 0, 20);
    assert_float_equal(nspp_avoid_speed_scale(&me, &o, 1, 1.0f, clear), 0.875f, 0.0f);
    /* Within 1/8 of a second's travel plus clear_px: no fraction is safe. */
    o = M(40.0f + 12.0f + clear, 0, 0, 0, 20);
    assert_float_equal(nspp_avoid_speed_scale(&me, &o, 1, 1.0f, clear), 0.0f, 0.0f);
    /* The same disk driving away as fast as this robot: never closer, full speed. */
    o.vel.x = 100.0f;
    assert_float_equal(nspp_avoid_speed_scale(&me, &o, 1, 1.0f, clear), 1.0f, 0.0f);
    /* clear_px INFINITY: following it is allowed, closing in on a slower one is not. */
    assert_float_equal(nspp_avoid_speed_scale(&me, &o, 1, 1.0f, INFINITY), 1.0f, 0.0f);
    o.vel.x = 50.0f;
    assert_float_equal(nspp_avoid_speed_scale(&me, &o, 1, 1.0f, INFINITY), 0.5f, 0.0f);
    /* Horizon 0 looks at the present only. */
    o = M(41.0f, 0, 0, 0, 20);
    assert_float_equal(nspp_avoid_speed_scale(&me, &o, 1, 0.0f, clear), 1.0f, 0.0f);
}

/* Seeded sweep of crossings: whatever fraction the scale picks, the robot never enters
 * another disk's predicted disk (radius + clear_px around its straight-line motion) over
 * the horizon when it started outside, and never gets closer when it started inside. */
static void test_avoid_speed_scale_never_enters_predicted_disk(void **state)
{
    (void)state;
    unsigned seed = 2021u;
    int slowed = 0, stopped = 0;
    const int trials = CHECK_ON_TARGET ? 400 : 4000; /* QEMU is slower */
    for (int trial = 0; trial < trials; trial++) {
        float v[8];
        for (int k = 0; k < 8; k++) {
            seed = seed * 1664525u + 1013904223u;
            v[k] = (float)(seed >> 8) / 16777216.0f;
        }
        const float h = 6.2831853f * v[0], ho = 6.2831853f * v[1];
        const nspp_avoid_motion me = M(0, 0, 100.0f * cosf(h), 100.0f * sinf(h), 20);
        nspp_avoid_motion o[2];
        o[0] = M(300.0f * v[2] - 150.0f, 300.0f * v[3] - 150.0f, 120.0f * v[4] * cosf(ho), 120.0f * v[4] * sinf(ho), 20);
        o[1] = M(300.0f * v[5] - 150.0f, 300.0f * v[6] - 150.0f, 0, 0, 20.0f + 10.0f * v[7]);
        const float T = 1.0f, clear = 3.0f;
        const float s = nspp_avoid_speed_scale(&me, o, 2, T, clear);
        assert_true(s >= 0.0f && s <= 1.0f);
        slowed += s > 0.0f && s < 1.0f;
        stopped += s == 0.0f;
        if (s == 0.0f)
            continue; /* standing: the other one's business */
        for (int k = 0; k < 2; k++) {
            const float g0 = sampled_gap(&me, 0.0f, &o[k], 0.0f);
            const float g = sampled_gap(&me, s, &o[k], T);
            if (g0 >= clear)
                assert_true(g >= clear - 1e-2f);
            else
                assert_true(g >= g0 - 1e-2f);
            assert_true(nspp_avoid_speed_margin(&me, s, &o[k], T, clear) >= -NSPP_AVOID_CLOSE_EPS_PX);
        }
    }
    /* The sweep does exercise the scaling, not only free runs. */
    assert_true(slowed > trials / 40);
    assert_true(stopped > trials / 40);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_avoid_defaults_and_validation),
        cmocka_unit_test(test_avoid_sector_radius_boundary),
        cmocka_unit_test(test_avoid_corridor_catches_side_approach),
        cmocka_unit_test(test_avoid_only_lower_priority_stops),
        cmocka_unit_test(test_avoid_nearest_cause_reported),
        cmocka_unit_test(test_avoid_speed_scale_boundary_head_on),
        cmocka_unit_test(test_avoid_speed_scale_never_enters_predicted_disk),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
