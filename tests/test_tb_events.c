/* Event log, animation and the failed-run summary (docs/events.md):
 * - a scripted collision on Box2D is logged with both bodies at the tick geometry says;
 * - a sector wait names the robot waited for, and a stall yield follows;
 * - --anim writes a GIF that giflib decodes with the expected frames;
 * - recorded scenarios replay to the stored event logs in tests/data/events/ (the
 *   regression: a behaviour change shows which event moved). Re-record one with
 *     build/testbed tests/data/events/NAME.json -q --events tests/data/events/NAME.jsonl */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <gif_lib.h>

#include <nspp/fleet.h>

#include "events.h"
#include "physics.h"
#include "render.h"
#include "run.h"
#include "scenario.h"
#include "tb_files.h"

#ifndef TB_SRCDIR
#define TB_SRCDIR "."
#endif

/* LeakSanitizer: OSMesa (llvmpipe) keeps a few small allocations for the process
 * lifetime (the --anim test renders frames). */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) { return "leak:libOSMesa.so\nleak:libLLVM\nleak:libgallium\n"; }

static tb_scenario sc; /* ~40 KiB: off the stack */
static tb_result res;

/* A temporary file name; removed by the caller. */
static void tmp_name(char *out, size_t n, const char *tag)
{
    snprintf(out, n, "/tmp/nspp_test_events_%ld_%s", (long)getpid(), tag);
}

/* The first line of text containing every one of the fragments, or NULL. */
static const char *find_line(const char *text, const char *const *frag, int n_frag, char *line, size_t n)
{
    for (const char *p = text; p && *p;) {
        const char *e = strchr(p, '\n');
        const size_t len = e ? (size_t)(e - p) : strlen(p);
        snprintf(line, n, "%.*s", (int)len, p);
        int all = 1;
        for (int k = 0; k < n_frag && all; k++)
            all = strstr(line, frag[k]) != NULL;
        if (all)
            return line;
        p = e ? e + 1 : NULL;
    }
    return NULL;
}

static double field_num(const char *line, const char *key)
{
    const char *p = strstr(line, key);
    assert_non_null(p);
    return strtod(p + strlen(key), NULL);
}

/* Robot 1 drives at 100 px/s into robot 2 standing 100 px ahead (surfaces 60 px
 * apart); robot 3 drives into an obstacle, robot 4 into the boundary. Each contact
 * begins in the physics step after which the bodies first overlap (geometry, from the
 * positions Box2D reports), and names both bodies. */
static void test_tb_events_scripted_collision_names_both_bodies(void **state)
{
    (void)state;
    const float dt = 0.038f, r = 20.0f, v = 100.0f;
    tb_physics *ph = tb_physics_new(600.0f, 600.0f, 0);
    assert_non_null(ph);
    const nspp_point box[] = {{300, 380}, {340, 380}, {340, 420}, {300, 420}};
    assert_int_equal(tb_physics_add_obstacle(ph, box, 4), 1);
    tb_physics_add_robot(ph, (nspp_vec){100.0f, 200.0f}, 0.0f, r);              /* 1 */
    tb_physics_add_robot(ph, (nspp_vec){200.0f, 200.0f}, 0.0f, r);              /* 2, parked */
    tb_physics_add_robot(ph, (nspp_vec){200.0f, 400.0f}, 0.0f, r);              /* 3 -> obstacle */
    tb_physics_add_robot(ph, (nspp_vec){500.0f, 540.0f}, 1.5707964f, r);        /* 4 -> bottom wall */
    char path[256];
    tmp_name(path, sizeof path, "collision.jsonl");
    const int prio[] = {1, 2, 3, 4};
    tb_events *ev = tb_events_new(path, prio, 4);
    assert_non_null(ev);
    long want_rr = -1, want_ro = -1, want_rw = -1;
    for (long t = 0; t < 40; t++) {
        tb_physics_drive(ph, 0, v, v, r);
        tb_physics_drive(ph, 1, 0.0f, 0.0f, r);
        tb_physics_drive(ph, 2, v, v, r);
        tb_physics_drive(ph, 3, v, v, r);
        tb_physics_step(ph, dt);
        tb_contact c[16];
        const int n = tb_physics_take_contacts(ph, c, 16);
        tb_events_contacts(ev, t, (float)(t + 1) * dt, c, n);
        /* Geometry after this step: the first tick at which each pair overlaps. */
        const nspp_vec a = tb_physics_robot_pos(ph, 0), b = tb_physics_robot_pos(ph, 1);
        const nspp_vec o = tb_physics_robot_pos(ph, 2), w = tb_physics_robot_pos(ph, 3);
        if (want_rr < 0 && hypotf(a.x - b.x, a.y - b.y) <= 2.0f * r + 0.01f)
            want_rr = t;
        /* Polygons and edges carry Box2D's skin, b2_polygonRadius = 0.01 m = 1 px. */
        if (want_ro < 0 && o.x + r >= 300.0f - 1.0f)
            want_ro = t;
        if (want_rw < 0 && w.y + r >= 600.0f - 1.0f)
            want_rw = t;
    }
    assert_int_equal(tb_events_close(ev), 0);
    tb_physics_free(ph);
    /* The kinematics: 60 px of gap at 3.8 px per tick closes in the 16th step (tick 15). */
    assert_int_equal(want_rr, 15);
    assert_int_equal(want_ro, (long)ceilf((80.0f - 1.0f) / (v * dt)) - 1);
    assert_int_equal(want_rw, (long)ceilf((40.0f - 1.0f) / (v * dt)) - 1);

    char *log = slurp(path);
    assert_non_null(log);
    char line[512], tick[32];
    snprintf(tick, sizeof tick, "\"tick\": %ld,", want_rr);
    const char *rr[] = {tick, "\"robot\": 1,", "\"event\": \"contact_begin\"", "\"with\": \"robot\", \"other\": 2"};
    if (!find_line(log, rr, 4, line, sizeof line))
        fail_msg("no robot 1 / robot 2 contact at tick %ld in:\n%s", want_rr, log);
    /* The contact point lies between the two centres, on the line y = 200. */
    const char *pt = strstr(line, "\"point\": [");
    assert_non_null(pt);
    const double px = strtod(pt + 10, NULL);
    assert_true(px > 100.0 + 3.8 * 15 && px < 200.0);
    assert_float_equal((float)strtod(strchr(pt, ',') + 1, NULL), 200.0f, 0.5f);
    assert_float_equal((float)field_num(line, "\"t\": "), (float)(want_rr + 1) * dt, 0.0006f);

    snprintf(tick, sizeof tick, "\"tick\": %ld,", want_ro);
    const char *ro[] = {tick, "\"robot\": 3,", "\"event\": \"contact_begin\"", "\"with\": \"obstacle\", \"other\": 0"};
    if (!find_line(log, ro, 4, line, sizeof line))
        fail_msg("no robot 3 / obstacle 0 contact at tick %ld in:\n%s", want_ro, log);
    snprintf(tick, sizeof tick, "\"tick\": %ld,", want_rw);
    const char *rw[] = {tick, "\"robot\": 4,", "\"event\": \"contact_begin\"", "\"with\": \"boundary\", \"other\": null"};
    if (!find_line(log, rw, 4, line, sizeof line))
        fail_msg("no robot 4 / boundary contact at tick %ld in:\n%s", want_rw, log);
    /* Nothing else touched robot 2's neighbours: exactly three contacts began. */
    int begins = 0;
    for (const char *p = log; (p = strstr(p, "contact_begin")); p++)
        begins++;
    assert_int_equal(begins, 3);
    free(log);
    unlink(path);
}

/* Robot 1 drives east; robot 2 (lower priority) is parked 70 px ahead, inside robot 1's
 * sector (h L = 90 px, 45 degrees). Robot 1 waits at once, and the log names robot 2;
 * after stall_s without progress it yields (a stall: no cycle). */
static void test_tb_events_sector_wait_names_the_robot_waited_for(void **state)
{
    (void)state;
    static nspp_fleet fleet;
    const nspp_polygon none[1] = {{NULL, 0}};
    nspp_map map;
    map.bounds = (nspp_rect){0, 0, 600, 400};
    map.shape = NSPP_WORLD_RECT;
    map.obstacles = none;
    map.n_obstacles = 0;
    nspp_robot_def rd[2];
    memset(rd, 0, sizeof rd);
    rd[0].priority = 1;
    rd[0].radius_px = 20.0f;
    rd[0].start = (nspp_vec){100.0f, 200.0f};
    rd[0].goal = (nspp_vec){500.0f, 200.0f};
    rd[0].speed_px_s = 100.0f;
    rd[1] = rd[0];
    rd[1].priority = 2;
    rd[1].start = rd[1].goal = (nspp_vec){170.0f, 200.0f};
    nspp_fleet_def def = nspp_fleet_def_default();
    def.avoid.priority_mode = NSPP_PRIORITY_PATH; /* the paper's rule: robot 1 waits for robot 2 */
    def.park_aside = false; /* robot 2 stays parked: the stall yield is what is logged */
    def.map = &map;
    def.robots = rd;
    def.n_robots = 2;
    assert_int_equal(nspp_fleet_init(&fleet, &def), NSPP_OK);
    char path[256];
    tmp_name(path, sizeof path, "sector.jsonl");
    const int prio[] = {1, 2};
    tb_events *ev = tb_events_new(path, prio, 2);
    assert_non_null(ev);
    const float dt = 0.038f;
    nspp_wheels w[2];
    for (long t = 0; t < 120; t++) {
        const float now = fleet.time_s;
        assert_int_equal(nspp_fleet_step(&fleet, dt, w), NSPP_OK);
        tb_events_fleet(ev, t, now, &fleet);
        nspp_fleet_integrate(&fleet, w, dt);
    }
    tb_ev_summary s;
    tb_events_summary(ev, 0, &s);
    assert_int_equal(tb_events_close(ev), 0);
    char *log = slurp(path);
    assert_non_null(log);
    char line[512];
    const char *first[] = {"\"tick\": 0,", "\"robot\": 1,", "\"event\": \"wait_begin\"", "\"cause\": \"sector\"",
                           "\"on\": 2"};
    if (!find_line(log, first, 5, line, sizeof line))
        fail_msg("no sector wait of robot 1 on robot 2 at tick 0 in:\n%s", log);
    /* Leg of robot 2 (already at its goal) ends at its first step. */
    const char *leg[] = {"\"tick\": 0,", "\"robot\": 2,", "\"event\": \"leg_arrived\"", "\"leg\": 1, \"of\": 1"};
    assert_non_null(find_line(log, leg, 4, line, sizeof line));
    /* stall_s = 3 s without progress: a yield (a stall, no cycle), at tick ceil(3 / dt). */
    const char *yb[] = {"\"robot\": 1,", "\"event\": \"yield_begin\"", "\"reason\": \"stall\", \"cycle\": null"};
    if (!find_line(log, yb, 3, line, sizeof line))
        fail_msg("no stall yield of robot 1 in:\n%s", log);
    const long yield_tick = (long)field_num(line, "\"tick\": ");
    assert_in_range(yield_tick, 78, 80);
    /* The wait it ends lasted from tick 0: the summary's longest wait says so. */
    assert_int_equal(s.longest_cause, TB_WAIT_SECTOR);
    assert_int_equal(s.longest_on, 1);
    assert_true(s.longest_wait_s >= 2.9f);
    free(log);
    unlink(path);
}

/* A controller that is not the fleet fills tb_ev_robot itself: a planner status that
 * turns into NSPP_ERR_CAPACITY is logged once with its limit, INVALID as a planner
 * error, and a guard wait with the robot it stops for. */
static void test_tb_events_capacity_and_planner_error(void **state)
{
    (void)state;
    char path[256];
    tmp_name(path, sizeof path, "status.jsonl");
    const int prio[] = {3, 7};
    tb_events *ev = tb_events_new(path, prio, 2);
    assert_non_null(ev);
    tb_ev_robot r;
    memset(&r, 0, sizeof r);
    r.priority = 3;
    r.legs_total = 1;
    r.state = "driving";
    r.wait_on = -1;
    r.plan_status = NSPP_OK;
    tb_events_robot(ev, 0, 0.0f, 0, &r);
    r.plan_status = NSPP_ERR_CAPACITY;
    r.limit = "NSPP_MAX_SITES";
    r.limit_value = NSPP_MAX_SITES;
    r.wait = TB_WAIT_GUARD;
    r.wait_on = 1;
    tb_events_robot(ev, 1, 0.5f, 0, &r);
    tb_events_robot(ev, 2, 1.0f, 0, &r); /* unchanged: nothing new */
    r.plan_status = NSPP_ERR_INVALID;
    r.wait = TB_WAIT_NONE;
    r.wait_on = -1;
    tb_events_robot(ev, 3, 1.5f, 0, &r);
    assert_int_equal(tb_events_count(ev), 4);
    assert_int_equal(tb_events_close(ev), 0);
    char *log = slurp(path);
    assert_non_null(log);
    char want[512];
    snprintf(want, sizeof want,
             "{\"t\": 0.500, \"tick\": 1, \"robot\": 3, \"event\": \"wait_begin\", \"cause\": \"guard\", \"on\": 7}\n"
             "{\"t\": 0.500, \"tick\": 1, \"robot\": 3, \"event\": \"capacity\", \"limit\": \"NSPP_MAX_SITES\", \"value\": %d}\n"
             "{\"t\": 1.500, \"tick\": 3, \"robot\": 3, \"event\": \"wait_end\", \"cause\": \"guard\", \"on\": 7, "
             "\"duration_s\": 1.000}\n"
             "{\"t\": 1.500, \"tick\": 3, \"robot\": 3, \"event\": \"planner_error\", \"status\": \"NSPP_ERR_INVALID\"}\n",
             NSPP_MAX_SITES);
    assert_string_equal(log, want);
    free(log);
    unlink(path);
}

/* --anim: a GIF giflib reads back, world-sized, with one image per frame tick, the
 * frame delay of every N ticks, and the robots drawn in it. */
static void test_tb_events_anim_is_a_valid_gif(void **state)
{
    (void)state;
    char file[256], err[TB_ERR_MAX], gif[256], frames[256];
    snprintf(file, sizeof file, "%s/maps/fig9.json", TB_SRCDIR);
    assert_int_equal(tb_scenario_load(file, &sc, err, sizeof err), 0);
    tmp_name(gif, sizeof gif, "run.gif");
    tmp_name(frames, sizeof frames, "frames");
    tb_run_opts o = tb_run_opts_default();
    o.quiet = 1;
    o.steps = 97;
    o.every = 8;
    o.anim_path = gif;
    o.frames_dir = frames;
    const int rc = tb_run(&sc, &o, &res);
    assert_true(rc == 0 || rc == 1);
    assert_int_equal(res.steps, 97);
    /* Frames at ticks 0, 8, ..., 96 and one after the last tick. */
    const int expect = (97 + 7) / 8 + 1;
    assert_int_equal(res.anim_frames, expect);
    assert_int_equal(res.frames, expect + 1); /* the PNGs: the same, plus final.png */

    int e = 0;
    GifFileType *g = DGifOpenFileName(gif, &e);
    assert_non_null(g);
    assert_int_equal(DGifSlurp(g), GIF_OK);
    assert_int_equal(g->ImageCount, expect);
    assert_int_equal(g->SWidth, sc.width_px);
    assert_int_equal(g->SHeight, sc.height_px);
    assert_non_null(g->SColorMap);
    GraphicsControlBlock gcb;
    assert_int_equal(DGifSavedExtensionToGCB(g, 1, &gcb), GIF_OK);
    assert_int_equal(gcb.DelayTime, (int)lrintf(8.0f * sc.tick_s * 100.0f));
    /* Composite every frame; robot 1's colour covers its final centre. */
    uint8_t *idx = calloc((size_t)g->SWidth * (size_t)g->SHeight, 1);
    assert_non_null(idx);
    for (int k = 0; k < g->ImageCount; k++) {
        const SavedImage *si = &g->SavedImages[k];
        const GifImageDesc *d = &si->ImageDesc;
        assert_true(d->Left >= 0 && d->Top >= 0 && d->Left + d->Width <= g->SWidth &&
                    d->Top + d->Height <= g->SHeight);
        for (int y = 0; y < d->Height; y++)
            memcpy(idx + (size_t)(y + d->Top) * (size_t)g->SWidth + (size_t)d->Left,
                   si->RasterBits + (size_t)y * (size_t)d->Width, (size_t)d->Width);
    }
    int robot1 = 0;
    for (int i = 0; i < res.n; i++)
        if (res.robots[i].priority == 1)
            robot1 = i;
    const nspp_vec p = res.robots[robot1].end_pos;
    const GifColorType c =
        g->SColorMap->Colors[idx[(size_t)lrintf(p.y + 8.0f) * (size_t)g->SWidth + (size_t)lrintf(p.x)]];
    uint8_t want[3];
    tb_render_robot_rgb(1, want);
    assert_true(abs(c.Red - want[0]) <= 40 && abs(c.Green - want[1]) <= 40 && abs(c.Blue - want[2]) <= 40);
    free(idx);
    DGifCloseFile(g, &e);
    unlink(gif);
    char cmd[600];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", frames);
    assert_int_equal(system(cmd), 0);
}

/* Replay tests/data/events/NAME.json and compare its event log with NAME.jsonl line by
 * line: the first difference is the event that moved. */
static void replay(const char *name)
{
    char file[256], want_path[256], got_path[256], err[TB_ERR_MAX];
    snprintf(file, sizeof file, "%s/tests/data/events/%s.json", TB_SRCDIR, name);
    snprintf(want_path, sizeof want_path, "%s/tests/data/events/%s.jsonl", TB_SRCDIR, name);
    tmp_name(got_path, sizeof got_path, "replay.jsonl");
    if (tb_scenario_load(file, &sc, err, sizeof err) != 0)
        fail_msg("%s", err);
    tb_run_opts o = tb_run_opts_default();
    o.quiet = 1;
    o.events_path = got_path;
    const int rc = tb_run(&sc, &o, &res);
    assert_true(rc == 0 || rc == 1);
    char *want = slurp(want_path), *got = slurp(got_path);
    assert_non_null(want);
    assert_non_null(got);
    const char *a = want, *b = got;
    for (int line = 1;; line++) {
        const char *ea = strchr(a, '\n'), *eb = strchr(b, '\n');
        const size_t la = ea ? (size_t)(ea - a) : strlen(a), lb = eb ? (size_t)(eb - b) : strlen(b);
        if (la != lb || memcmp(a, b, la) != 0)
            fail_msg("%s: event %d moved:\n  stored: %.*s\n  now:    %.*s\nIf the change is intended, re-record: "
                     "build/testbed tests/data/events/%s.json -q --events tests/data/events/%s.jsonl",
                     name, line, (int)la, a, (int)lb, b, name, name);
        if (!ea || !eb)
            break;
        a = ea + 1;
        b = eb + 1;
    }
    free(want);
    free(got);
    unlink(got_path);
}

static void test_tb_events_regress_fig12b(void **state)
{
    (void)state;
    replay("fig12b");
}

static void test_tb_events_regress_crossing(void **state)
{
    (void)state;
    replay("crossing");
}

/* Robot 1 parks in the only door; robot 2 follows it (docs/paper.md#follow-higher) until
 * it parks, has no route from then on, and the run stops after 60 s without motion. */
static void test_tb_events_regress_blocked(void **state)
{
    (void)state;
    replay("blocked");
    assert_int_equal(res.arrived, 1);
    assert_true(res.stalled);
    assert_string_equal(res.robots[1].longest_wait_cause, "no_route");
    assert_int_equal(res.robots[1].longest_wait_on, 1);
    assert_string_equal(res.robots[1].doing, "waiting (no route; nearest higher robot 1)");
    assert_true(res.robots[1].doing_s >= 60.0f);
}

/* A failed run ends with one line per robot that did not arrive; a one-robot run has no
 * robot-robot clearance ("-", JSON null), never -1. */
static void test_tb_events_failed_run_says_what_each_robot_did(void **state)
{
    (void)state;
    char file[256], err[TB_ERR_MAX], out_path[256], json_path[256];
    snprintf(file, sizeof file, "%s/tests/data/events/crossing.json", TB_SRCDIR);
    assert_int_equal(tb_scenario_load(file, &sc, err, sizeof err), 0);
    tb_run_opts o = tb_run_opts_default();
    o.quiet = 1;
    o.steps = 40; /* far too short: nobody arrives */
    assert_int_equal(tb_run(&sc, &o, &res), 1);
    tmp_name(out_path, sizeof out_path, "summary.txt");
    FILE *f = fopen(out_path, "w");
    assert_non_null(f);
    tb_result_print(f, &sc, &res);
    fclose(f);
    char *text = slurp(out_path);
    assert_non_null(text);
    int lines = 0;
    for (const char *p = text; (p = strstr(p, " did not arrive (leg 1 of ")); p++)
        lines++;
    assert_int_equal(lines, res.n - res.arrived);
    assert_non_null(strstr(text, "robot 1 did not arrive (leg 1 of 1): "));
    assert_non_null(strstr(text, " for the last "));
    free(text);
    unlink(out_path);

    /* A robot with every leg done but aside (docs/agent.md#parked-robots) is not in, and
     * its line says it is aside, not "leg 2 of 1 ... arrived": the door of `blocked` with
     * the rule on, stopped while robot 1 waits aside for robot 2. */
    snprintf(file, sizeof file, "%s/tests/data/events/blocked.json", TB_SRCDIR);
    assert_int_equal(tb_scenario_load(file, &sc, err, sizeof err), 0);
    sc.nspp.park_aside = 1;
    o.steps = 150;
    assert_int_equal(tb_run(&sc, &o, &res), 1);
    assert_int_equal(res.robots[0].legs_done, res.robots[0].legs_total);
    assert_true(res.robots[0].arrival_s < 0.0f);
    f = fopen(out_path, "w");
    assert_non_null(f);
    tb_result_print(f, &sc, &res);
    fclose(f);
    text = slurp(out_path);
    assert_non_null(text);
    assert_non_null(strstr(text, "robot 1 did not arrive (aside, 1 of 1 legs done): parked aside for robot 2 for the last "));
    assert_non_null(strstr(text, "robot 2 did not arrive (leg 1 of 1): "));
    assert_null(strstr(text, "leg 2 of 1"));
    assert_null(strstr(text, "): arrived for the last"));
    free(text);
    unlink(out_path);
    snprintf(file, sizeof file, "%s/tests/data/events/crossing.json", TB_SRCDIR);
    assert_int_equal(tb_scenario_load(file, &sc, err, sizeof err), 0);

    /* One robot: no pair to measure. */
    sc.n_robots = 1;
    assert_int_equal(tb_scenario_check(&sc, err, sizeof err), 0);
    o.steps = 10;
    assert_int_equal(tb_run(&sc, &o, &res), 1);
    assert_false(isfinite(res.min_clear_rr_px));
    f = fopen(out_path, "w");
    assert_non_null(f);
    tb_result_print(f, &sc, &res);
    fclose(f);
    text = slurp(out_path);
    assert_non_null(strstr(text, "min clearance: robot-robot -  robot-obstacle "));
    assert_null(strstr(text, "-1.0"));
    free(text);
    tmp_name(json_path, sizeof json_path, "summary.json");
    assert_int_equal(tb_result_write_json(json_path, &sc, &res), 0);
    text = slurp(json_path);
    assert_non_null(strstr(text, "\"robot_robot\": null"));
    free(text);

    /* A baseline plans nothing and has no fleet waits: "-" and null, not 0. */
    o.method = TB_METHOD_ORCA;
    assert_int_equal(tb_run(&sc, &o, &res), 1);
    assert_int_equal(tb_result_write_json(json_path, &sc, &res), 0);
    text = slurp(json_path);
    assert_non_null(strstr(text, "\"sector_waits\": null, \"route_waits\": null, \"yields\": null"));
    assert_non_null(strstr(text, "\"plans\": 0, \"mean_ms\": null"));
    assert_non_null(strstr(text, "\"longest_wait_s\": null"));
    free(text);
    f = fopen(out_path, "w");
    assert_non_null(f);
    tb_result_print(f, &sc, &res);
    fclose(f);
    text = slurp(out_path);
    char row[128];
    snprintf(row, sizeof row, "  %12s  %11s  %6s\n", "-", "-", "-"); /* sector_waits, route_waits, yields */
    assert_non_null(strstr(text, row));
    free(text);
    unlink(out_path);
    unlink(json_path);
}

/* A floor the loader accepts but the agents' planners cannot hold: the rejection names
 * the limit and the count each agent's planner reports (nspp_planner_capacity), not only
 * the status. Extra corners every 2 px on fig9's obstacle edges need far more than
 * NSPP_MAX_SITES static sites. */
static void test_tb_events_agent_capacity_names_limit_and_count(void **state)
{
    (void)state;
    char file[256], err[TB_ERR_MAX];
    snprintf(file, sizeof file, "%s/maps/fig9.json", TB_SRCDIR);
    assert_int_equal(tb_scenario_load(file, &sc, err, sizeof err), 0);
    sc.nspp.edge_spacing_px = 2.0f;
    sc.nspp.set.edge_spacing = 1;
    tb_run_opts o = tb_run_opts_default();
    o.quiet = 1;
    assert_int_equal(tb_run(&sc, &o, &res), 2);
    const char *p = strstr(res.error, ": rejected by nspp_agent_init: NSPP_ERR_CAPACITY (sites: ");
    assert_non_null(p);
    long needed = 0, limit = 0;
    assert_int_equal(sscanf(strstr(p, "(sites: ") + 8, "%ld needed, NSPP_MAX_SITES %ld)", &needed, &limit), 2);
    assert_int_equal(limit, NSPP_MAX_SITES);
    assert_true(needed > NSPP_MAX_SITES);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tb_events_scripted_collision_names_both_bodies),
        cmocka_unit_test(test_tb_events_sector_wait_names_the_robot_waited_for),
        cmocka_unit_test(test_tb_events_capacity_and_planner_error),
        cmocka_unit_test(test_tb_events_anim_is_a_valid_gif),
        cmocka_unit_test(test_tb_events_regress_fig12b),
        cmocka_unit_test(test_tb_events_regress_crossing),
        cmocka_unit_test(test_tb_events_regress_blocked),
        cmocka_unit_test(test_tb_events_failed_run_says_what_each_robot_did),
        cmocka_unit_test(test_tb_events_agent_capacity_names_limit_and_count),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
