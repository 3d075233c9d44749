/* Cortex-M4F port of a core fleet test: two robots swap sides of a small map around a
 * block; every tick keeps them apart (centre distance >= 2 radii) and off the block, and
 * both arrive. Plus the init statuses. The fleet (default capacities) is static. */
#include <math.h>

#include <nspp/fleet.h>
#include <nspp/geom.h>

#include "fw_test.h"

static nspp_fleet fleet;
static nspp_wheels w[2];

static const nspp_point block[4] = {{180, 110}, {220, 110}, {220, 190}, {180, 190}};
static const nspp_polygon obstacles[1] = {{block, 4}};
static const nspp_map map = {{0, 0, 400, 300}, NSPP_WORLD_RECT, obstacles, 1};

static nspp_robot_def robot(int prio, float sx, float sy, float gx, float gy, float heading)
{
    nspp_robot_def r;
    r.priority = prio;
    r.radius_px = 15.0f;
    r.start = (nspp_vec){sx, sy};
    r.goal = (nspp_vec){gx, gy};
    r.heading_rad = heading;
    r.speed_px_s = 100.0f;
    r.round_trips = 0;
    return r;
}

static void test_fleet_two_robots_swap_and_arrive(void)
{
    const nspp_robot_def defs[2] = {robot(1, 60, 150, 340, 150, 0.0f), robot(2, 340, 160, 60, 140, NSPP_PI)};
    nspp_fleet_def d = nspp_fleet_def_default();
    d.map = &map;
    d.robots = defs;
    d.n_robots = 2;
    FW_CHECK_STATUS(nspp_fleet_init(&fleet, &d), NSPP_OK);
    FW_CHECK_EQ(nspp_fleet_count(&fleet), 2);
    int t;
    float closest = 1e9f;
    for (t = 0; t < 600 && !nspp_fleet_done(&fleet); t++) {
        FW_CHECK_STATUS(nspp_fleet_step(&fleet, 0.038f, w), NSPP_OK);
        nspp_fleet_integrate(&fleet, w, 0.038f);
        const nspp_robot *a = nspp_fleet_robot(&fleet, 0), *b = nspp_fleet_robot(&fleet, 1);
        const float dx = a->pos.x - b->pos.x, dy = a->pos.y - b->pos.y;
        const float dab = sqrtf(dx * dx + dy * dy);
        closest = dab < closest ? dab : closest;
        FW_CHECK(dab >= 30.0f);
        FW_CHECK(nspp_geom_dist_point_polygon(a->pos, block, 4) >= 15.0f - 0.5f);
        FW_CHECK(nspp_geom_dist_point_polygon(b->pos, block, 4) >= 15.0f - 0.5f);
    }
    FW_CHECK(nspp_fleet_done(&fleet));
    for (int i = 0; i < 2; i++) {
        const nspp_robot *r = nspp_fleet_robot(&fleet, i);
        FW_CHECK_EQ(r->state, NSPP_ROBOT_ARRIVED);
        FW_CHECK_EQ(r->legs_done, r->legs_total);
    }
    /* 280 px at 100 px/s is at least 74 ticks: no shortcut through the physics. */
    FW_CHECK(t >= 70);
    FW_CHECK(closest >= 30.0f);
}

static void test_fleet_init_statuses(void)
{
    nspp_robot_def defs[2] = {robot(1, 60, 150, 340, 150, 0.0f), robot(1, 340, 160, 60, 140, 0.0f)};
    nspp_fleet_def d = nspp_fleet_def_default();
    d.map = &map;
    d.robots = defs;
    d.n_robots = 2;
    FW_CHECK_STATUS(nspp_fleet_init(&fleet, &d), NSPP_ERR_INVALID); /* duplicate priority */
    defs[1].priority = 2;
    defs[1].goal = (nspp_vec){200.0f, 150.0f}; /* inside the block */
    FW_CHECK_STATUS(nspp_fleet_init(&fleet, &d), NSPP_ERR_INVALID);
    d.n_robots = NSPP_MAX_ROBOTS + 1;
    FW_CHECK_STATUS(nspp_fleet_init(&fleet, &d), NSPP_ERR_CAPACITY);
    d.n_robots = 1;
    FW_CHECK_STATUS(nspp_fleet_init(&fleet, &d), NSPP_OK);
    FW_CHECK_STATUS(nspp_fleet_step(&fleet, 0.0f, w), NSPP_ERR_INVALID);
}

int main(void)
{
    static const fw_test tests[] = {
        FW_TEST(test_fleet_two_robots_swap_and_arrive),
        FW_TEST(test_fleet_init_statuses),
    };
    return fw_run("fleet", tests, FW_COUNT(tests));
}
