/* Warehouse scale (docs/scale.md): a fleet on a generated warehouse floor with windowed
 * plans, on the kinematic integrator (no physics): no two robots overlap and no robot
 * enters a rack at any tick, and every robot arrives; and a floor beyond the capacities
 * is refused with the limit named. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>

#include <nspp/fleet.h>
#include <nspp/gvd.h>

#include "warehouse.h" /* tools/warehouse.h: the floors of tools/gen_warehouse.sh */

static nspp_fleet fleet;
static wh_floor wh;

/* Run the crossing pattern of N robots on an S px floor with window_px; returns ticks. */
static int run_warehouse(int S, int N, float window_px, int max_ticks)
{
    wh_make_floor(S, &wh);
    static nspp_robot_def rd[NSPP_MAX_ROBOTS];
    assert_int_equal(wh_make_robots(&wh, N, rd), N);
    nspp_fleet_def def = nspp_fleet_def_default();
    def.map = &wh.map;
    def.robots = rd;
    def.n_robots = N;
    def.planner.window_px = window_px;
    assert_int_equal(nspp_fleet_init(&fleet, &def), NSPP_OK);
    static nspp_wheels w[NSPP_MAX_ROBOTS];
    const float dt = 0.038f;
    float min_gap = INFINITY, min_rack = INFINITY;
    int t = 0, windowed = 0;
    for (; t < max_ticks && !nspp_fleet_done(&fleet); t++) {
        assert_int_equal(nspp_fleet_step(&fleet, dt, w), NSPP_OK);
        for (int i = 0; i < N; i++) /* each agent owns its planner */
            windowed += nspp_planner_stats_get(&fleet.agents[i].planner)->windowed;
        nspp_fleet_integrate(&fleet, w, dt);
        for (int i = 0; i < N; i++) {
            const nspp_robot *a = nspp_fleet_robot(&fleet, i);
            const float c = nspp_gvd_static_clearance(&wh.map, a->pos) - a->def.radius_px;
            min_rack = c < min_rack ? c : min_rack;
            for (int j = i + 1; j < N; j++) {
                const nspp_robot *b = nspp_fleet_robot(&fleet, j);
                const float g = hypotf(a->pos.x - b->pos.x, a->pos.y - b->pos.y) - a->def.radius_px - b->def.radius_px;
                min_gap = g < min_gap ? g : min_gap;
            }
        }
    }
    int arrived = 0;
    for (int i = 0; i < N; i++)
        arrived += nspp_fleet_robot(&fleet, i)->state == NSPP_ROBOT_ARRIVED;
    printf("  warehouse %d px, %d robots, window %.0f px: %d ticks, %d arrived, min robot gap %.2f px, "
           "min rack clearance %.2f px, %d agent-ticks after a windowed plan\n",
           S, N, (double)window_px, t, arrived, (double)min_gap, (double)min_rack, windowed);
    assert_int_equal(arrived, N);
    assert_true(min_gap >= 0.0f);
    assert_true(min_rack >= 0.0f);
    return t;
}

static void test_scale_warehouse_fleet_windowed_no_overlap_all_arrive(void **state)
{
    (void)state;
    run_warehouse(2000, 8, 400.0f, 4000);
}

static void test_scale_floor_beyond_the_sites_capacity_names_it(void **state)
{
    (void)state;
    wh_make_floor(10000, &wh); /* 1 705 racks: about 23 000 static sites */
    static nspp_robot_def rd[2];
    assert_int_equal(wh_make_robots(&wh, 2, rd), 2);
    nspp_fleet_def def = nspp_fleet_def_default();
    def.map = &wh.map;
    def.robots = rd;
    def.n_robots = 2;
    assert_int_equal(nspp_fleet_init(&fleet, &def), NSPP_ERR_CAPACITY);
    /* The first agent's planner refused the floor and names the limit. */
    const nspp_capacity_info *c = nspp_planner_capacity(&fleet.agents[0].planner);
    assert_int_equal(c->limit, NSPP_LIMIT_SITES);
    assert_string_equal(nspp_limit_name(c->limit), "NSPP_MAX_SITES");
    assert_true(c->needed > NSPP_MAX_SITES);
    assert_false(c->at_least);
    printf("  10000 px floor: %s: %ld needed, %s %ld\n", nspp_limit_what(c->limit), (long)c->needed,
           nspp_limit_name(c->limit), nspp_limit_value(c->limit));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_scale_warehouse_fleet_windowed_no_overlap_all_arrive),
        cmocka_unit_test(test_scale_floor_beyond_the_sites_capacity_names_it),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
