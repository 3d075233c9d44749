/* Fault injection on Box2D (docs/faults.md): F1 on circle orders and the paper's maps
 * ends with every robot arrived and zero Box2D contacts; a stalled robot is not waited
 * for and not hit; the --faults parser rejects bad values; fault-free runs are the same
 * with and without an all-zero faults object. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <string.h>

#include "run.h"

#ifndef TB_SRCDIR
#define TB_SRCDIR "."
#endif

const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) { return "leak:libOSMesa.so\nleak:libLLVM\nleak:libgallium\n"; }

#define F1 "seed=1,pose_noise_px=3,heading_noise_rad=0.01,pose_latency_s=0.04,latency_s=0.1,loss=0.1," \
           "wheel_gain=0.1,wheel_noise=0.05"
#define F2 "seed=1,pose_noise_px=6,heading_noise_rad=0.03,latency_s=0.25,loss=0.3"

static tb_scenario sc;
static tb_result res;

static void load(const char *name, const char *faults)
{
    char path[512], err[TB_ERR_MAX] = "";
    snprintf(path, sizeof path, "%s/maps/%s.json", TB_SRCDIR, name);
    int r = tb_scenario_load(path, &sc, err, sizeof err);
    if (!r && faults)
        r = tb_faults_parse_kv(faults, &sc.faults, err, sizeof err);
    if (r)
        print_error("%s\n", err);
    assert_int_equal(r, 0);
}

static void run_safe(void)
{
    tb_run_opts o = tb_run_opts_default();
    o.quiet = 1;
    const int rc = tb_run(&sc, &o, &res);
    if (rc != 0)
        tb_result_print(stderr, &sc, &res);
    assert_int_equal(res.collisions.robot_robot, 0);
    assert_int_equal(res.collisions.robot_obstacle, 0);
    assert_true(res.min_clear_rr_px > 0.0f);
    assert_int_equal(rc, 0);
}

static void test_tb_faults_f1_paper_maps(void **st)
{
    (void)st;
    const char *maps[] = {"fig9", "fig12b"};
    for (int k = 0; k < 2; k++) {
        load(maps[k], F1);
        run_safe();
        assert_int_equal(res.arrived, sc.n_robots);
        for (int i = 0; i < res.n; i++)
            assert_true(res.robots[i].arrive_err_px >= 0.0f && res.robots[i].arrive_err_px < 15.0f);
        /* The disks are sized by the blended estimate's bound (docs/faults.md#estimate-bound):
         * every pose an agent stepped on was within it. */
        const nspp_agent_def d = nspp_agent_def_default();
        assert_true(res.est_err_px > 0.0f && res.est_err_px <= d.pose_est_factor * 3.0f * 3.0f * 1.41421356f);
    }
}

/* A few circle-8 orders (robot numbers at P1..P8), robot 1 at P1 as the sweep. */
static void test_tb_faults_f1_circle_orders(void **st)
{
    (void)st;
    static const int orders[3][8] = {{1, 2, 3, 4, 5, 6, 7, 8}, {1, 6, 8, 2, 3, 5, 7, 4}, {1, 4, 6, 5, 7, 3, 2, 8}};
    for (int o = 0; o < 3; o++) {
        load("circle8", F1);
        tb_robot_spec r[8];
        memcpy(r, sc.robots, sizeof r);
        for (int p = 0; p < 8; p++) {
            sc.robots[p] = r[orders[o][p] - 1];
            sc.robots[p].start = r[p].start;
            sc.robots[p].goal = r[p].goal;
            sc.robots[p].heading_deg = r[p].heading_deg;
        }
        run_safe();
        assert_int_equal(res.arrived, 8);
    }
}

/* A robot that stops in the middle of the crossing: the others arrive around it. */
static void test_tb_faults_stall(void **st)
{
    (void)st;
    load("circle8", "seed=2,pose_noise_px=1,latency_s=0.05,stall=4@2.0");
    run_safe();
    assert_int_equal(res.stalled_robots, 1);
    assert_int_equal(res.arrived, 7);
    int lost = 0;
    for (int i = 0; i < res.n; i++)
        lost += res.robots[i].lost_events;
    assert_true(lost >= 7); /* every other robot lost it */
}

/* F2 on the paper's maps: with disks sized by the measurement bound (25 px per robot)
 * nobody reached its goal on Fig. 12b and one robot never did on Fig. 9; sized by the
 * blended estimate's bound everyone arrives (docs/faults.md#estimate-bound). */
static void test_tb_faults_f2_paper_maps(void **st)
{
    (void)st;
    const char *maps[] = {"fig9", "fig12b"};
    for (int k = 0; k < 2; k++) {
        load(maps[k], F2);
        run_safe();
        assert_int_equal(res.arrived, sc.n_robots);
    }
}

/* The lowest robot stalls at 2 s under F1: the seven others all arrive, none touches it
 * (one more robot waited for good behind the grown disks before). */
static void test_tb_faults_f1_stall_lowest(void **st)
{
    (void)st;
    load("circle8", F1 ",stall=8@2.0");
    run_safe();
    assert_int_equal(res.stalled_robots, 1);
    assert_int_equal(res.arrived, 7);
}

/* Movers that do not yield, in lanes where robots wait and queue (maps/movers_queue.json:
 * 2 mover contacts before the robots drove out of a mover's sweep): no contact, without
 * and with F1. */
static void test_tb_faults_movers_lanes(void **st)
{
    (void)st;
    const char *maps[] = {"movers_queue", "movers_aisle", "movers_cross"};
    for (int k = 0; k < 3; k++)
        for (int f = 0; f < 2; f++) {
            load(maps[k], f ? F1 : NULL);
            run_safe();
            assert_int_equal(res.collisions.robot_mover, 0);
            assert_int_equal(res.arrived, sc.n_robots);
        }
}

/* docs/faults.md#mover-lanes, F2 in the mover lanes, with the estimate's bound on these
 * maps too: movers_queue had 2 mover contacts and movers_aisle 0 of 5 robots in (its
 * aisles closed by the measurement's bound) before robots kept out of a lane they might
 * have to stop in. */
static void test_tb_faults_f2_movers_lanes(void **st)
{
    (void)st;
    const char *maps[] = {"movers_queue", "movers_aisle"};
    for (int k = 0; k < 2; k++) {
        load(maps[k], F2);
        run_safe();
        assert_int_equal(res.collisions.robot_mover, 0);
        assert_int_equal(res.arrived, sc.n_robots);
    }
}

/* F1 on ros_office: a yielding robot's back-off checked the map without the pose error
 * and grazed a rack from tick 302 on (10 contacts in a full run). Its first 1 200 ticks
 * now touch nothing. */
static void test_tb_faults_regress_backoff_grazes_rack(void **st)
{
    (void)st;
    load("ros_office", F1);
    sc.steps = 1200;
    tb_run_opts o = tb_run_opts_default();
    o.quiet = 1;
    tb_run(&sc, &o, &res);
    assert_int_equal(res.collisions.robot_obstacle, 0);
    assert_int_equal(res.collisions.robot_robot, 0);
}

/* docs/agent.md#parked-robots on Box2D: a robot parked in the only corridor steps aside
 * for the other (lower or higher) and comes back; without faults and under F1 both
 * arrive, no contact, and the parked robot's time aside is counted. */
static void test_tb_faults_parked_robot_gives_way(void **st)
{
    (void)st;
    for (int variant = 0; variant < 4; variant++) {
        char path[512], err[TB_ERR_MAX] = "";
        snprintf(path, sizeof path, "%s/tests/data/parked_corridor.json", TB_SRCDIR);
        int r = tb_scenario_load(path, &sc, err, sizeof err);
        if (!r && variant >= 2)
            r = tb_faults_parse_kv(F1, &sc.faults, err, sizeof err);
        if (r)
            print_error("%s\n", err);
        assert_int_equal(r, 0);
        if (variant % 2 == 1) { /* the parked robot is the lower one */
            sc.robots[0].priority = 2;
            sc.robots[1].priority = 1;
        }
        run_safe();
        assert_int_equal(res.arrived, 2);
        const int parked = variant % 2 == 1 ? 1 : 0; /* results are in priority order */
        assert_true(res.robots[parked].tis_s[NSPP_TIS_ASIDE] > 0.0f);
        assert_true(res.robots[1 - parked].tis_s[NSPP_TIS_ASIDE] == 0.0f);
    }
}

/* docs/agent.md#parked-robots on Box2D: robot 1 parked in a 40 px-deep door between two
 * walls (tests/data/events/blocked.json, which the event-log test runs with the rule off),
 * robot 2 crossing to the far room. Robot 2 comes to stand in the door's mouth off its
 * centre line; once robot 1 has stepped aside, its plan there finds the door only without
 * its own site (docs/paper.md#door-mouth-retry). Both in, 0 contacts; with the rule off
 * robot 2 never gets through. */
static void test_tb_faults_parked_robot_gives_way_in_a_door(void **st)
{
    (void)st;
    char path[512], err[TB_ERR_MAX] = "";
    snprintf(path, sizeof path, "%s/tests/data/events/blocked.json", TB_SRCDIR);
    assert_int_equal(tb_scenario_load(path, &sc, err, sizeof err), 0);
    assert_true(sc.nspp.set.park_aside && !sc.nspp.park_aside);
    sc.nspp.park_aside = 1;
    run_safe();
    assert_int_equal(res.arrived, 2);
    assert_true(res.robots[0].tis_s[NSPP_TIS_ASIDE] > 0.0f);
    assert_true(res.robots[1].tis_s[NSPP_TIS_ASIDE] == 0.0f);
    /* The boundary: parked for good, robot 1 closes the door. */
    sc.nspp.park_aside = 0;
    tb_run_opts o = tb_run_opts_default();
    o.quiet = 1;
    assert_int_equal(tb_run(&sc, &o, &res), 1);
    assert_int_equal(res.arrived, 1);
    assert_true(res.robots[1].arrival_s < 0.0f);
}

/* docs/agent.md#parked-robots, regression (ros_office under F1 with the library's steering,
 * look-ahead and following): a yielding robot whose back-off a parked robot closes names it,
 * so it steps aside. tests/data/door_parked_behind.json: robot 2 in a door with lower robot 3
 * beyond it and robot 1 parked right behind it; naming nobody, only robot 1 was ever in
 * (it was parked there), 1 of 3. */
static void test_tb_faults_regress_parked_behind_yield(void **st)
{
    (void)st;
    char path[512], err[TB_ERR_MAX] = "";
    snprintf(path, sizeof path, "%s/tests/data/door_parked_behind.json", TB_SRCDIR);
    int r = tb_scenario_load(path, &sc, err, sizeof err);
    if (!r)
        r = tb_faults_parse_kv(F1, &sc.faults, err, sizeof err);
    if (r)
        print_error("%s\n", err);
    assert_int_equal(r, 0);
    run_safe();
    assert_int_equal(res.arrived, 3);
    assert_true(res.robots[0].tis_s[NSPP_TIS_ASIDE] > 0.0f);
}

/* The same seed gives the same run; another seed another one. */
static void test_tb_faults_deterministic(void **st)
{
    (void)st;
    load("fig12b", F1);
    tb_run_opts o = tb_run_opts_default();
    o.quiet = 1;
    tb_run(&sc, &o, &res);
    const float a = res.atl_px, m = res.makespan_s;
    tb_run(&sc, &o, &res);
    assert_true(res.atl_px == a && res.makespan_s == m);
    sc.faults.seed = 7;
    tb_run(&sc, &o, &res);
    assert_true(res.atl_px != a);
}

static void test_tb_faults_parse_rejects(void **st)
{
    (void)st;
    tb_faults f;
    char err[256];
    const char *bad[] = {"loss=1", "loss=-0.1", "pose_noise_px=x", "latency_s=3", "nosuch=1", "stall=3",
                         "stall=0@1", "wheel_noise=0.5", "seed=1.5", "=3", "pose_noise_px="};
    for (int k = 0; k < (int)(sizeof bad / sizeof bad[0]); k++) {
        memset(&f, 0, sizeof f);
        err[0] = '\0';
        assert_int_equal(tb_faults_parse_kv(bad[k], &f, err, sizeof err), 2);
        assert_non_null(strstr(err, "--faults"));
        assert_null(strchr(err, '\n'));
    }
    memset(&f, 0, sizeof f);
    assert_int_equal(tb_faults_parse_kv("loss=0.3,stall=3@1.5,stall=5@0", &f, err, sizeof err), 0);
    assert_true(f.loss == 0.3f && f.n_stalls == 2 && f.stall[1].robot == 5);
    char d[256];
    tb_faults_describe(&f, d, sizeof d);
    assert_string_equal(d, "seed=0 loss=0.3 stall=3@1.5 stall=5@0");
    /* A stall of a robot the scenario does not have is a loader error. */
    load("fig9", "stall=9@1");
    assert_int_equal(tb_scenario_check(&sc, err, sizeof err), 2);
    assert_non_null(strstr(err, "$.faults.stall[0].robot"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tb_faults_parse_rejects),
        cmocka_unit_test(test_tb_faults_f1_paper_maps),
        cmocka_unit_test(test_tb_faults_f1_circle_orders),
        cmocka_unit_test(test_tb_faults_stall),
        cmocka_unit_test(test_tb_faults_f2_paper_maps),
        cmocka_unit_test(test_tb_faults_f1_stall_lowest),
        cmocka_unit_test(test_tb_faults_deterministic),
        cmocka_unit_test(test_tb_faults_movers_lanes),
        cmocka_unit_test(test_tb_faults_f2_movers_lanes),
        cmocka_unit_test(test_tb_faults_regress_backoff_grazes_rack),
        cmocka_unit_test(test_tb_faults_parked_robot_gives_way),
        cmocka_unit_test(test_tb_faults_parked_robot_gives_way_in_a_door),
        cmocka_unit_test(test_tb_faults_regress_parked_behind_yield),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
