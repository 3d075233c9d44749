#include "check.h"
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <nspp/fleet.h>
#include <nspp/livelock.h>

#define TICK 0.038f

/* ---------------------------------------------------------------- the detector */

static void test_livelock_defaults_and_validation(void **state)
{
    (void)state;
    nspp_livelock_def d = nspp_livelock_def_default();
    assert_true(nspp_livelock_def_valid(&d));
    assert_true(d.after_s == 12.0f && d.min_yields == 2 && d.max_level == 3);
    d.after_s = 0.0f;
    assert_false(nspp_livelock_def_valid(&d));
    d = nspp_livelock_def_default();
    d.after_s = NAN;
    assert_false(nspp_livelock_def_valid(&d));
    d = nspp_livelock_def_default();
    d.min_yields = 0;
    assert_false(nspp_livelock_def_valid(&d));
    d = nspp_livelock_def_default();
    d.max_level = 9;
    assert_false(nspp_livelock_def_valid(&d));
}

/* Stalled for after_s with min_yields yields started: the level rises, yields double;
 * each further window raises it again up to max_level; progress clears it. */
static void test_livelock_repeated_yields_without_progress_escalate(void **state)
{
    (void)state;
    const nspp_livelock_def d = nspp_livelock_def_default();
    nspp_livelock l;
    memset(&l, 0, sizeof l);
    assert_true(nspp_livelock_yield_scale(&l) == 1.0f);
    int ticks = 0;
    while (l.level == 0 && ticks < 10000) {
        nspp_livelock_tick(&l, &d, false, TICK);
        if (++ticks == 100)
            assert_true(nspp_livelock_yield_scale(&l) == 1.0f); /* the second yield, same length */
    }
    assert_int_equal(l.level, 1);
    assert_int_equal(l.events, 1);
    assert_in_range(ticks, (int)(12.0f / TICK) - 1, (int)(12.0f / TICK) + 1);
    assert_true(nspp_livelock_yield_scale(&l) == 2.0f);
    for (int k = 0; k < 5; k++) { /* every window with 2 yields: one level more, capped */
        (void)nspp_livelock_yield_scale(&l);
        for (int t = 0; t < (int)(12.0f / TICK) + 2; t++)
            nspp_livelock_tick(&l, &d, false, TICK);
        (void)nspp_livelock_yield_scale(&l);
    }
    assert_int_equal(l.level, 3);
    assert_true(nspp_livelock_yield_scale(&l) == 8.0f);
    assert_true(l.events >= 3);
    nspp_livelock_tick(&l, &d, true, TICK); /* progress */
    assert_int_equal(l.level, 0);
    assert_true(nspp_livelock_yield_scale(&l) == 1.0f);
    const int events = l.events;
    nspp_livelock_reset(&l);
    assert_int_equal(l.events, events);
}

/* A stall with fewer yields than min_yields is the waiting-chain rule's, not a live-lock. */
static void test_livelock_stall_without_repeated_yields_is_not_one(void **state)
{
    (void)state;
    const nspp_livelock_def d = nspp_livelock_def_default();
    nspp_livelock l;
    memset(&l, 0, sizeof l);
    (void)nspp_livelock_yield_scale(&l);
    for (int t = 0; t < 2000; t++)
        nspp_livelock_tick(&l, &d, false, TICK);
    assert_int_equal(l.level, 0);
    assert_int_equal(l.events, 0);
    /* Progress now and then keeps it clear, however many yields. */
    nspp_livelock_tick(&l, &d, true, TICK);
    for (int t = 0; t < 2000; t++) {
        if (t % 50 == 0)
            (void)nspp_livelock_yield_scale(&l);
        nspp_livelock_tick(&l, &d, t % 200 == 199, TICK);
    }
    assert_int_equal(l.events, 0);
}

/* ---------------------------------------------------------------- in a fleet */

/* A corridor 80 px wide between two blocks; the lower robot 2 is parked in it (its goal
 * is its start) and, with park_aside off, nothing moves a parked robot, so robot 1, which must pass,
 * stops in its sector, stalls, yields (no detour: backs off), comes back, stalls again:
 * repeated yields without progress. The detector sees it and the yields grow. */
static const nspp_point blk_a[] = {{300, 0}, {600, 0}, {600, 400}, {300, 400}};
static const nspp_point blk_b[] = {{300, 480}, {600, 480}, {600, 880}, {300, 880}};
static const nspp_polygon corridor[] = {{blk_a, 4}, {blk_b, 4}};
static const nspp_map k_corridor = {{0, 0, 880, 880}, NSPP_WORLD_RECT, corridor, 2};
static nspp_fleet fleet;

static nspp_robot_def robot(int prio, float sx, float sy, float gx, float gy)
{
    nspp_robot_def r;
    memset(&r, 0, sizeof r);
    r.priority = prio;
    r.radius_px = 20.0f;
    r.start = (nspp_vec){sx, sy};
    r.goal = (nspp_vec){gx, gy};
    r.heading_rad = 0.0f;
    r.speed_px_s = 100.0f;
    return r;
}

static void test_livelock_parked_robot_in_a_corridor_is_detected(void **state)
{
    (void)state;
    nspp_fleet_def d = nspp_fleet_def_default();
    d.park_aside = false; /* a parked robot that never moves (the paper): docs/agent.md#parked-robots */
    const nspp_robot_def rs[2] = {robot(1, 100, 440, 800, 440), robot(2, 450, 440, 450, 440)};
    d.map = &k_corridor;
    d.robots = rs;
    d.n_robots = 2;
    assert_int_equal(nspp_fleet_init(&fleet, &d), NSPP_OK);
    static nspp_wheels w[NSPP_MAX_ROBOTS];
    float longest_yield = 0.0f, min_gap = 1e9f;
    for (int t = 0; t < (int)(90.0f / TICK); t++) {
        (void)nspp_fleet_step(&fleet, TICK, w);
        nspp_fleet_integrate(&fleet, w, TICK);
        const nspp_agent *a = nspp_fleet_agent(&fleet, 0);
        longest_yield = fmaxf(longest_yield, a->yield_left_s);
        const nspp_robot *r0 = nspp_fleet_robot(&fleet, 0), *r1 = nspp_fleet_robot(&fleet, 1);
        min_gap = fminf(min_gap, hypotf(r0->pos.x - r1->pos.x, r0->pos.y - r1->pos.y) - 40.0f);
    }
    const nspp_agent *a = nspp_fleet_agent(&fleet, 0);
    printf("  corridor: robot 1 yielded %d times, %d live-locks detected, longest yield %.1f s, level %d, "
           "smallest gap %.2f px\n", a->yields, a->livelock.events, (double)longest_yield, a->livelock.level,
           (double)min_gap);
    assert_true(a->yields >= 3);
    assert_true(a->livelock.events >= 1);
    assert_true(longest_yield > d.yield_s * 1.5f); /* a doubled yield ran */
    assert_true(min_gap > 0.0f);                   /* the yields never drive into the parked robot */
    assert_int_not_equal(a->state, NSPP_ROBOT_ARRIVED);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_livelock_defaults_and_validation),
        cmocka_unit_test(test_livelock_repeated_yields_without_progress_escalate),
        cmocka_unit_test(test_livelock_stall_without_repeated_yields_is_not_one),
        cmocka_unit_test(test_livelock_parked_robot_in_a_corridor_is_detected),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
