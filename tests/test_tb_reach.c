/* Load-time reachability: a start or goal that the static map cuts off is bad input
 * (exit 2, one line naming the file, the robot and start/goal/leg); a goal that only
 * robots block still loads. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>

#include "reach.h"
#include "scenario.h"

#ifndef TB_SRCDIR
#define TB_SRCDIR "."
#endif

static tb_scenario sc; /* ~40 KiB: off the stack */

/* A 400 x 400 world, robot 1 (radius 20) from `start` to `goal`, the given obstacles;
 * extra robots appended verbatim. */
static int load(const char *start, const char *goal, const char *obstacles, const char *extra, char *err,
                size_t n)
{
    char text[4096];
    snprintf(text, sizeof text,
             "{\"name\": \"reach\", \"world\": {\"width\": 400, \"height\": 400},\n"
             " \"robots\": [{\"priority\": 1, \"radius\": 20, \"start\": %s, \"goal\": %s}%s],\n"
             " \"obstacles\": [%s]}",
             start, goal, extra ? extra : "", obstacles);
    err[0] = '\0';
    return tb_scenario_parse(text, strlen(text), "maps/reach.json", &sc, err, n);
}

/* Four walls of a room [x0, x1] x [y0, y1], 10 px thick, with a door of `door` px in
 * the middle of its top wall (0: closed). */
static void room(char *out, size_t n, int x0, int y0, int x1, int y1, int door)
{
    const int t = 10, mid = (x0 + x1) / 2;
    if (door > 0)
        snprintf(out, n,
                 "{\"polygon\": [[%d,%d],[%d,%d],[%d,%d],[%d,%d]]},"
                 "{\"polygon\": [[%d,%d],[%d,%d],[%d,%d],[%d,%d]]},",
                 x0, y0, mid - door / 2, y0, mid - door / 2, y0 + t, x0, y0 + t, mid + door / 2, y0, x1, y0, x1,
                 y0 + t, mid + door / 2, y0 + t);
    else
        snprintf(out, n, "{\"polygon\": [[%d,%d],[%d,%d],[%d,%d],[%d,%d]]},", x0, y0, x1, y0, x1, y0 + t, x0,
                 y0 + t);
    char rest[512];
    snprintf(rest, sizeof rest,
             "{\"polygon\": [[%d,%d],[%d,%d],[%d,%d],[%d,%d]]},"
             "{\"polygon\": [[%d,%d],[%d,%d],[%d,%d],[%d,%d]]},"
             "{\"polygon\": [[%d,%d],[%d,%d],[%d,%d],[%d,%d]]}",
             x0, y1 - t, x1, y1 - t, x1, y1, x0, y1,                 /* bottom */
             x0, y0 + t, x0 + t, y0 + t, x0 + t, y1 - t, x0, y1 - t, /* left */
             x1 - t, y0 + t, x1, y0 + t, x1, y1 - t, x1 - t, y1 - t); /* right */
    strncat(out, rest, n - strlen(out) - 1);
}

static void test_tb_reach_wall_across_floor_cuts_the_leg(void **state)
{
    (void)state;
    char err[TB_ERR_MAX];
    /* A wall from the left boundary to the right one. */
    assert_int_equal(load("[100, 80]", "[300, 320]", "{\"polygon\": [[0,190],[400,190],[400,210],[0,210]]}", NULL,
                          err, sizeof err),
                     2);
    assert_non_null(strstr(err, "maps/reach.json: $.robots[0]: robot 1: leg cut off"));
    assert_null(strchr(err, '\n'));
    tb_reach_cut cut;
    assert_int_equal(tb_reach_check(&sc, err, sizeof err, &cut), 2); /* the loader's verdict, called directly */
    assert_int_equal(cut, TB_REACH_LEG);
    /* The same wall with a 100 px opening at the right end: reachable. */
    assert_int_equal(load("[100, 80]", "[300, 320]", "{\"polygon\": [[0,190],[300,190],[300,210],[0,210]]}", NULL,
                          err, sizeof err),
                     0);
    assert_int_equal(tb_reach_check(&sc, err, sizeof err, &cut), 0);
    assert_int_equal(cut, TB_REACH_OK);
}

static void test_tb_reach_goal_in_closed_room(void **state)
{
    (void)state;
    char err[TB_ERR_MAX], obs[2048];
    room(obs, sizeof obs, 220, 220, 380, 380, 0);
    assert_int_equal(load("[80, 80]", "[300, 300]", obs, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "maps/reach.json: $.robots[0].goal: robot 1: goal [300, 300] cut off"));
    /* Start in the room, goal outside: the start is cut off. */
    assert_int_equal(load("[300, 300]", "[80, 80]", obs, NULL, err, sizeof err), 2);
    assert_non_null(strstr(err, "maps/reach.json: $.robots[0].start: robot 1: start [300, 300] cut off"));
}

static void test_tb_reach_gap_narrower_than_the_robot(void **state)
{
    (void)state;
    char err[TB_ERR_MAX], obs[2048];
    /* A 30 px door: narrower than the robot's 40 px diameter. */
    room(obs, sizeof obs, 200, 160, 390, 390, 30);
    assert_int_equal(load("[80, 80]", "[295, 300]", obs, NULL, err, sizeof err), 2);
    if (!strstr(err, "$.robots[0].goal: robot 1: goal [295, 300] cut off")) fail_msg("%s", err);
    /* A 44 px door is wider than the body but narrower than 2 x (radius + margin) plus the
     * grid's slack: still cut off at radius 20 + margin 2. */
    room(obs, sizeof obs, 200, 160, 390, 390, 44);
    assert_int_equal(load("[80, 80]", "[295, 300]", obs, NULL, err, sizeof err), 2);
    /* A 90 px door lets it in. */
    room(obs, sizeof obs, 200, 160, 390, 390, 90);
    assert_int_equal(load("[80, 80]", "[295, 300]", obs, NULL, err, sizeof err), 0);
}

static void test_tb_reach_second_robot_and_radius_named(void **state)
{
    (void)state;
    char err[TB_ERR_MAX], obs[2048];
    /* 60 px door: robot 1 (radius 20) gets in, robot 2 (radius 30) does not. */
    room(obs, sizeof obs, 200, 160, 390, 390, 60);
    assert_int_equal(load("[80, 80]", "[295, 300]", obs,
                          ", {\"priority\": 2, \"radius\": 30, \"start\": [80, 300], \"goal\": [300, 240]}", err,
                          sizeof err),
                     2);
    assert_non_null(strstr(err, "$.robots[1].goal: robot 2: goal [300, 240] cut off"));
    assert_non_null(strstr(err, "radius 30 px + margin 2 px"));
}

static void test_tb_reach_goal_blocked_only_by_robots_loads(void **state)
{
    (void)state;
    char err[TB_ERR_MAX];
    /* A 100 px corridor in a wall; robot 1 parks in it (start = goal region), robot 2's
     * goal is behind it. Robots are a run-time matter: the scenario loads. */
    const char *wall = "{\"polygon\": [[0,190],[150,190],[150,210],[0,210]]},"
                       "{\"polygon\": [[250,190],[400,190],[400,210],[250,210]]}";
    assert_int_equal(load("[200, 100]", "[200, 200]", wall,
                          ", {\"priority\": 2, \"radius\": 20, \"start\": [60, 60], \"goal\": [200, 330]}", err,
                          sizeof err),
                     0);
}

/* The files the docs quote (docs/events.md#unreachable-at-load). */
static void test_tb_reach_files(void **state)
{
    (void)state;
    static const struct {
        const char *file, *expect;
    } cases[] = {
        {"wall_across_floor.json", "wall_across_floor.json: $.robots[0]: robot 1: leg cut off: the static map separates "
                                   "start [440, 100] from goal [440, 780] (free regions of 50% and 50% of the floor"},
        {"goal_in_closed_room.json", "goal_in_closed_room.json: $.robots[0].goal: robot 1: goal [600, 600] cut off: it "
                                     "lies in a closed region (3% of the floor: a room, or behind a gap narrower than "
                                     "about 50 px) with no path to its start (97%)"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; k++) {
        char file[256], err[TB_ERR_MAX];
        snprintf(file, sizeof file, "%s/tests/data/reach/%s", TB_SRCDIR, cases[k].file);
        assert_int_equal(tb_scenario_load(file, &sc, err, sizeof err), 2);
        if (!strstr(err, cases[k].expect))
            fail_msg("%s\n  expected: %s", err, cases[k].expect);
    }
}

static void test_tb_reach_every_map_loads(void **state)
{
    (void)state;
    static const char *maps[] = {"fig9", "fig12a", "fig12b", "fig12c", "fig12d", "movers",
                                 "circle4", "circle8", "circle16", "circle32"};
    for (size_t k = 0; k < sizeof maps / sizeof maps[0]; k++) {
        char file[256], err[TB_ERR_MAX];
        snprintf(file, sizeof file, "%s/maps/%s.json", TB_SRCDIR, maps[k]);
        if (tb_scenario_load(file, &sc, err, sizeof err) != 0)
            fail_msg("%s", err);
        tb_reach_cut cut = TB_REACH_LEG;
        assert_int_equal(tb_reach_check(&sc, err, sizeof err, &cut), 0);
        assert_int_equal(cut, TB_REACH_OK);
    }
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tb_reach_wall_across_floor_cuts_the_leg),
        cmocka_unit_test(test_tb_reach_goal_in_closed_room),
        cmocka_unit_test(test_tb_reach_gap_narrower_than_the_robot),
        cmocka_unit_test(test_tb_reach_second_robot_and_radius_named),
        cmocka_unit_test(test_tb_reach_goal_blocked_only_by_robots_loads),
        cmocka_unit_test(test_tb_reach_files),
        cmocka_unit_test(test_tb_reach_every_map_loads),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
