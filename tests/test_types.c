#include "check.h"
#include <string.h>

#include <nspp/agent.h>
#include <nspp/fleet.h>
#include <nspp/grid.h>
#include <nspp/planner.h>
#include <nspp/types.h>

static void test_types_status_names_are_distinct(void **state)
{
    (void)state;
    const nspp_status all[] = {NSPP_OK, NSPP_ERR_INVALID, NSPP_ERR_CAPACITY, NSPP_ERR_NO_PATH, NSPP_ERR_RANGE,
                               NSPP_ERR_CONFIG};
    const int n = (int)(sizeof all / sizeof all[0]);
    for (int i = 0; i < n; i++) {
        assert_non_null(nspp_status_str(all[i]));
        assert_string_not_equal(nspp_status_str(all[i]), "NSPP_ERR_UNKNOWN");
        for (int j = i + 1; j < n; j++)
            assert_string_not_equal(nspp_status_str(all[i]), nspp_status_str(all[j]));
    }
    assert_string_equal(nspp_status_str(NSPP_OK), "NSPP_OK");
    assert_string_equal(nspp_status_str(NSPP_ERR_CAPACITY), "NSPP_ERR_CAPACITY");
    assert_string_equal(nspp_status_str(NSPP_ERR_CONFIG), "NSPP_ERR_CONFIG");
    assert_string_equal(nspp_status_str((nspp_status)-99), "NSPP_ERR_UNKNOWN");
}

static void test_types_errors_are_negative(void **state)
{
    (void)state;
    assert_true(NSPP_ERR_INVALID < 0 && NSPP_ERR_CAPACITY < 0 && NSPP_ERR_NO_PATH < 0 && NSPP_ERR_RANGE < 0 &&
                NSPP_ERR_CONFIG < 0);
    assert_int_equal(NSPP_OK, 0);
}

/* A caller compiled with other capacities passes another sizeof through the init macros
 * (NSPP_CONFIG_SIZEOF): called directly with the size one more or one less, as such a
 * caller would, the entry points return NSPP_ERR_CONFIG and write nothing. */
static nspp_grid grid_ws;
static nspp_planner planner_ws;
static nspp_agent agent_ws;
#if !CHECK_ON_TARGET /* every robot's agent in one struct: the host's (a robot runs one agent) */
static nspp_fleet fleet_ws;
#endif

static void test_types_config_size_mismatch_is_reported_untouched(void **state)
{
    (void)state;
    const nspp_rect world = {0, 0, 880, 880};
    const size_t sizes[] = {sizeof(nspp_grid) - 4, sizeof(nspp_grid) + 4, sizeof(nspp_grid) / 2, 0};
    for (int i = 0; i < 4; i++) {
        memset(&grid_ws, 0xA5, sizeof grid_ws);
        assert_int_equal((nspp_grid_init)(&grid_ws, world, 4, sizes[i]), NSPP_ERR_CONFIG);
        const unsigned char *b = (const unsigned char *)&grid_ws;
        for (size_t k = 0; k < sizeof grid_ws; k++)
            assert_int_equal(b[k], 0xA5);
    }
    assert_int_equal(nspp_grid_init(&grid_ws, world, 4), NSPP_OK); /* the macro: matching size */

    static const nspp_point box[] = {{300, 300}, {420, 300}, {420, 380}, {300, 380}};
    static const nspp_polygon obstacles[] = {{box, 4}};
    static const nspp_map map = {{0, 0, 880, 880}, NSPP_WORLD_RECT, obstacles, 1};
    const nspp_planner_def def = nspp_planner_def_default();
    memset(&planner_ws, 0x5A, sizeof planner_ws);
    assert_int_equal((nspp_planner_init)(&planner_ws, &def, &map, sizeof(nspp_planner) - 8), NSPP_ERR_CONFIG);
    const unsigned char *b = (const unsigned char *)&planner_ws;
    for (size_t k = 0; k < sizeof planner_ws; k++)
        assert_int_equal(b[k], 0x5A);
    assert_int_equal(nspp_planner_init(&planner_ws, &def, &map), NSPP_OK);
}

/* The same for one robot's agent and the fleet of agents. */
static void test_types_config_size_mismatch_agent_and_fleet(void **state)
{
    (void)state;
    static const nspp_map map = {{0, 0, 880, 880}, NSPP_WORLD_RECT, NULL, 0};
    nspp_agent_def ad = nspp_agent_def_default();
    ad.robot = (nspp_robot_def){.priority = 1, .radius_px = 20, .start = {100, 100}, .goal = {700, 700},
                                .speed_px_s = 100};
    memset(&agent_ws, 0x3C, sizeof agent_ws);
    assert_int_equal((nspp_agent_init)(&agent_ws, &ad, &map, sizeof(nspp_agent) + 16), NSPP_ERR_CONFIG);
    const unsigned char *b = (const unsigned char *)&agent_ws;
    for (size_t k = 0; k < sizeof agent_ws; k++)
        assert_int_equal(b[k], 0x3C);
    assert_int_equal(nspp_agent_init(&agent_ws, &ad, &map), NSPP_OK);

#if !CHECK_ON_TARGET
    nspp_fleet_def fd = nspp_fleet_def_default();
    fd.map = &map;
    fd.robots = &ad.robot;
    fd.n_robots = 1;
    memset(&fleet_ws, 0xC3, sizeof fleet_ws);
    assert_int_equal((nspp_fleet_init)(&fleet_ws, &fd, sizeof(nspp_fleet) - 16), NSPP_ERR_CONFIG);
    b = (const unsigned char *)&fleet_ws;
    for (size_t k = 0; k < sizeof fleet_ws; k++)
        assert_int_equal(b[k], 0xC3);
    assert_int_equal(nspp_fleet_init(&fleet_ws, &fd), NSPP_OK);
#endif
}

/* The ABI the library is built for: 8-byte points and 12-byte disks everywhere; on the
 * target 32-bit pointers, and an FPU that is on (startup enables CPACR) and computes in
 * single precision. */
static void test_types_layout_and_float(void **state)
{
    (void)state;
    assert_int_equal(sizeof(nspp_point), 8);
    assert_int_equal(sizeof(nspp_vec), 8);
    assert_int_equal(sizeof(nspp_disk), 12);
    assert_float_equal(NSPP_PI, 3.14159265f, 1e-6f);
    volatile float big = 16777216.0f, one = 1.0f;
    assert_true(big + one == big);
    volatile float two = 2.0f;
    const float r = __builtin_sqrtf(two);
    assert_float_equal(r * r, 2.0f, 1e-6f);
#if CHECK_ON_TARGET
    assert_int_equal(sizeof(void *), 4);
#endif
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_types_status_names_are_distinct),
        cmocka_unit_test(test_types_errors_are_negative),
        cmocka_unit_test(test_types_layout_and_float),
        cmocka_unit_test(test_types_config_size_mismatch_is_reported_untouched),
        cmocka_unit_test(test_types_config_size_mismatch_agent_and_fleet),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
