/* Scenario runs on Box2D: every paper map ends with every robot arrived (all trips)
 * and zero collisions; a run with frames writes its PNGs and final.png. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "run.h"

#ifndef TB_SRCDIR
#define TB_SRCDIR "."
#endif

/* LeakSanitizer: OSMesa (llvmpipe) keeps a few small allocations for the process
 * lifetime; they are not ours. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) { return "leak:libOSMesa.so\nleak:libLLVM\nleak:libgallium\n"; }

static tb_scenario sc;
static tb_result res;

static void load(const char *name)
{
    char path[512], err[TB_ERR_MAX] = "";
    snprintf(path, sizeof path, "%s/maps/%s.json", TB_SRCDIR, name);
    const int r = tb_scenario_load(path, &sc, err, sizeof err);
    if (r)
        print_error("%s\n", err);
    assert_int_equal(r, 0);
}

/* 1: run with "nspp": {"narrow_gaps": true} (docs/paper.md#narrow-gaps). */
static int narrow_override;

static void run_clean(const char *name, int round_trips_override)
{
    load(name);
    if (narrow_override) {
        sc.nspp.narrow_gaps = 1;
        sc.nspp.set.narrow_gaps = 1;
    }
    if (round_trips_override >= 0)
        for (int i = 0; i < sc.n_robots; i++)
            sc.robots[i].round_trips = round_trips_override;
    tb_run_opts o = tb_run_opts_default();
    o.quiet = 1;
    const int rc = tb_run(&sc, &o, &res);
    if (rc != 0)
        tb_result_print(stderr, &sc, &res);
    assert_int_equal(res.collisions.robot_robot, 0);
    assert_int_equal(res.collisions.robot_obstacle, 0);
    assert_int_equal(res.arrived, sc.n_robots);
    for (int i = 0; i < res.n; i++) {
        assert_int_equal(res.robots[i].legs_done, res.robots[i].legs_total);
        assert_true(res.robots[i].arrival_s > 0.0f);
        assert_true(res.robots[i].length_px > 0.0f);
    }
    assert_int_equal(rc, 0);
    assert_true(res.ok);
    /* Eq. 7-8 are consistent with the per-robot lengths. */
    float sum = 0.0f, mx = 0.0f;
    for (int i = 0; i < res.n; i++) {
        sum += res.robots[i].length_px;
        mx = res.robots[i].length_px > mx ? res.robots[i].length_px : mx;
    }
    assert_float_equal(res.atl_px, sum / (float)res.n, 1e-2f);
    assert_float_equal(res.mtl_px, mx, 1e-3f);
    /* Geometry agrees with Box2D: no overlap without a begin-contact. */
    assert_true(res.n < 2 || res.min_clear_rr_px > -0.5f);
    assert_true(res.min_clear_ro_px > -0.5f);
}

static void test_tb_scenarios_fig9_round_trips(void **state)
{
    (void)state;
    /* Two round trips (the paper ran 25; make bench territory). */
    run_clean("fig9", 2);
    for (int i = 0; i < res.n; i++) {
        const tb_robot_result *b = &res.robots[i];
        assert_int_equal(b->n_legs, 4);
        float sum = 0.0f;
        for (int k = 0; k < b->n_legs; k++)
            sum += b->leg_len_px[k];
        assert_float_equal(sum, b->length_px, 0.5f);
    }
    /* Paper §4.1: robot 1 plans around static obstacles only, so its trajectory is
     * almost the same on every trip (outbound legs 0 and 2, return legs 1 and 3). */
    const tb_robot_result *r1 = &res.robots[0];
    assert_int_equal(r1->priority, 1);
    assert_float_equal(r1->leg_len_px[2], r1->leg_len_px[0], 0.03f * r1->leg_len_px[0]);
    assert_float_equal(r1->leg_len_px[3], r1->leg_len_px[1], 0.03f * r1->leg_len_px[1]);
}

static void test_tb_scenarios_fig12a(void **state)
{
    (void)state;
    run_clean("fig12a", -1);
}

/* Narrow gaps on the paper's maps: every map stays clean (Box2D contacts, arrivals), and
 * on Fig. 12a robot 4 takes the gap between the middle and right obstacles instead of the
 * way round (1094 px without the switch). */
static void test_tb_scenarios_paper_maps_narrow_gaps(void **state)
{
    (void)state;
    static const char *const maps[] = {"fig12a", "fig12b", "fig12c", "fig12d", "fig9"};
    narrow_override = 1;
    for (int k = 0; k < 5; k++) {
        run_clean(maps[k], -1);
        if (k == 0) {
            assert_int_equal(res.robots[3].priority, 4);
            assert_true(res.robots[3].length_px < 800.0f);
        }
    }
    narrow_override = 0;
}

static void test_tb_scenarios_fig12b(void **state)
{
    (void)state;
    run_clean("fig12b", -1);
}

static void test_tb_scenarios_fig12c(void **state)
{
    (void)state;
    run_clean("fig12c", -1);
}

static void test_tb_scenarios_fig12d(void **state)
{
    (void)state;
    run_clean("fig12d", -1);
}

static void test_tb_scenarios_circle4(void **state)
{
    (void)state;
    run_clean("circle4", -1);
}

static void test_tb_scenarios_circle8(void **state)
{
    (void)state;
    run_clean("circle8", -1);
}

static void test_tb_scenarios_movers(void **state)
{
    (void)state;
    run_clean("movers", -1);
}

static void test_tb_scenarios_straight_run_has_straight_length(void **state)
{
    (void)state;
    /* One robot, nothing in the way: the trajectory is the straight distance. */
    const char *text = "{\"world\": {\"width\": 400, \"height\": 400},"
                       " \"robots\": [{\"priority\": 1, \"radius\": 20, \"start\": [100, 60], \"goal\": [100, 340]}]}";
    char err[TB_ERR_MAX];
    assert_int_equal(tb_scenario_parse(text, strlen(text), "straight.json", &sc, err, sizeof err), 0);
    tb_run_opts o = tb_run_opts_default();
    o.quiet = 1;
    assert_int_equal(tb_run(&sc, &o, &res), 0);
    assert_float_equal(res.robots[0].length_px, 280.0f, 3.0f);
    assert_float_equal(res.robots[0].arrival_s, 2.8f, 0.2f); /* 100 px/s */
    assert_float_equal(res.makespan_s, res.robots[0].arrival_s, 1e-6f);
}

static void test_tb_scenarios_frames_and_final_picture(void **state)
{
    (void)state;
    char dir[] = "/tmp/test_tb_scenarios_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char frames[600], final[700], first[700];
    snprintf(frames, sizeof frames, "%s/frames", dir);
    load("fig12a");
    tb_run_opts o = tb_run_opts_default();
    o.quiet = 1;
    o.frames_dir = frames;
    o.every = 50;
    o.steps = 120; /* frames at 0, 50, 100, the last tick and final.png */
    const int rc = tb_run(&sc, &o, &res);
    assert_int_equal(rc, 1); /* 120 ticks are not enough to arrive */
    assert_int_equal(res.frames, 5);
    snprintf(final, sizeof final, "%s/final.png", frames);
    snprintf(first, sizeof first, "%s/frame_000000.png", frames);
    struct stat st;
    assert_int_equal(stat(final, &st), 0);
    assert_true(st.st_size > 1000);
    assert_int_equal(stat(first, &st), 0);
    char cmd[800];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tb_scenarios_straight_run_has_straight_length),
        cmocka_unit_test(test_tb_scenarios_frames_and_final_picture),
        cmocka_unit_test(test_tb_scenarios_fig9_round_trips),
        cmocka_unit_test(test_tb_scenarios_fig12a),
        cmocka_unit_test(test_tb_scenarios_fig12b),
        cmocka_unit_test(test_tb_scenarios_fig12c),
        cmocka_unit_test(test_tb_scenarios_fig12d),
        cmocka_unit_test(test_tb_scenarios_paper_maps_narrow_gaps),
        cmocka_unit_test(test_tb_scenarios_circle4),
        cmocka_unit_test(test_tb_scenarios_circle8),
        cmocka_unit_test(test_tb_scenarios_movers),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
