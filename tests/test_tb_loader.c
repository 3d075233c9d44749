/* Scenario loader: every map loads; every error class gives its one-line message with
 * the JSON path, and status 2. */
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

#include "cli.h"
#include "scenario.h"
#include "sweep.h"
/* The hand copies of the paper maps that planner tests, bench and firmware compile in. */
#include "paper_maps.h" /* generated from maps/NAME.json by tools/gen_maps.c */

#ifndef TB_SRCDIR
#define TB_SRCDIR "."
#endif

static tb_scenario sc; /* ~40 KiB: keep it off the stack */

typedef struct bad_case {
    const char *file;   /* under tests/data/ */
    const char *expect; /* exact substring of the message */
} bad_case;

static const bad_case BAD[] = {
    {"bad_syntax.json", "bad_syntax.json:3:"},
    {"bad_syntax.json", "JSON syntax error near"},
    {"bad_empty.json", "bad_empty.json:1:1: JSON syntax error: unexpected end of file"},
    {"bad_not_object.json", ": $: expected an object, got an array"},
    {"bad_type_radius.json", ": $.robots[2].radius: expected a positive number, got \"abc\""},
    {"bad_negative_radius.json", ": $.robots[0].radius: expected a positive number, got -5"},
    {"bad_missing_goal.json", ": $.robots[0]: missing field \"goal\""},
    {"bad_missing_world.json", ": $: missing field \"world\""},
    {"bad_unknown_field.json", ": $.robots[0].raduis: unknown field (did you mean \"radius\"?"},
    {"bad_unknown_top.json", ": $.obstacle: unknown field (did you mean \"obstacles\"?"},
    {"bad_nonfinite.json", ": $.tick: expected a positive number, got a number out of range (inf)"},
    {"bad_world_zero.json", ": $.world.width: expected an integer in 1 ... 100000, got 0"},
    {"bad_world_too_big.json", ": $.world: 4000 x 4000 px at 4 px cells needs 1000000 grid cells, more than NSPP_GRID_MAX_CELLS"},
    {"bad_world_shape.json", ": $.world.shape: expected \"rect\" or \"circle\", got \"square\""},
    {"bad_polygon_self_intersect.json", ": $.obstacles[0].polygon: not a simple polygon"},
    {"bad_polygon_zero_area.json", ": $.obstacles[0].polygon: zero area"},
    {"bad_polygon_two_vertices.json", ": $.obstacles[0].polygon: expected at least 3 vertices, got 2"},
    {"bad_polygon_float_vertex.json", ": $.obstacles[0].polygon[1][0]: expected an integer"},
    {"bad_start_outside.json", ": $.robots[1].start: [900, 60] is outside the world"},
    {"bad_start_near_wall.json", ": $.robots[1].start: [300, 15] is 15.0 px from the world boundary, closer than radius + margin (22 px)"},
    {"bad_goal_in_obstacle.json", ": $.robots[1].goal: [440, 440] is inside obstacle $.obstacles[0]"},
    {"bad_goal_in_margin.json", ": $.robots[1].goal: [440, 520] is 20.0 px from obstacle $.obstacles[0], closer than radius + margin (22 px)"},
    {"bad_duplicate_priority.json", ": $.robots[2].priority: 1 is already used by $.robots[0]"},
    {"bad_duplicate_field.json", ": $.tick: duplicate field"},
    {"bad_overlapping_starts.json", ": $.robots[1].start: overlaps the start of $.robots[0]"},
    {"bad_too_many_robots.json", ": $.robots: 33 robots, more than NSPP_MAX_ROBOTS (32)"},
    {"bad_too_many_obstacles.json", ": $.obstacles: 65 obstacles, more than NSPP_MAX_OBSTACLES (64)"},
    {"bad_too_many_vertices.json", ": $.obstacles[0].polygon: 65 vertices, more than NSPP_MAX_POLY_VERTICES (64)"},
    {"bad_too_many_movers.json", ": $.moving_obstacles: 9 moving obstacles, more than NSPP_MAX_MOVERS (8)"},
    {"bad_too_many_mover_points.json", ": $.moving_obstacles[0].path: 33 points, more than NSPP_MAX_MOVER_POINTS (32)"},
    {"bad_method.json", ": $.method: expected \"nspp\", \"sda\", \"roa\", \"orca\" or \"whca\", got \"astar\""},
    {"bad_round_trips_float.json", ": $.robots[0].round_trips: expected an integer, got 1.5"},
    {"bad_point_shape.json", ": $.robots[0].start: expected a point [x, y], got an array"},
    {"bad_nspp_cell.json", ": $.nspp.cell: expected an integer in 1 ... 1000, got 0"},
    {"bad_nspp_window.json", ": $.nspp.window: expected 0 (the full diagram) or a window of at least 1 px, got 0.5"},
    {"bad_sector_h.json", ": $.nspp.sector_h: expected h >= 4 (paper"},
    {"bad_nspp_steer.json", ": $.nspp.steer_rad: expected 0 (the paper's law) or a heading error below pi/2 rad, got 2"},
    {"bad_nspp_steer_gain.json", ": $.nspp.steer_gain: expected a gain in (0, 1], got 1.5"},
    {"bad_nspp_narrow_gaps.json", ": $.nspp.narrow_gaps: expected true or false, got 1"},
    {"bad_nspp_peer_lookahead.json", ": $.nspp.peer_lookahead: expected a horizon in [0, 2] s, got 2.5"},
    {"bad_nspp_follow.json", ": $.nspp.follow: expected an angle in [0, 90] degrees, got 95"},
    /* regressions found by make fuzz: input bytes must not break the one-line message */
    {"fuzz_scenario_newline_in_key.json", ": $.a?b: unknown field"},
    {"bad_syntax_control_char.json", ":2:11: JSON syntax error near '?}'"},
    /* issue 18: what slipped past the checks */
    {"bad_nul_escape_key.json", ":8:8: \\u0000 (NUL) in a string"},
    {"bad_nul_escape_name.json", ":2:13: \\u0000 (NUL) in a string"},
    {"bad_comment_type.json", ": $.$comment: expected a string, got 5"},
    {"bad_invalid_utf8_key.json", ":8:6: not UTF-8 text (byte 0xff)"},
    {"bad_speed_huge.json", ": $.robots[0].speed: 9.22337e+18 px/s moves 3.50488e+17 px a tick, more than the 200 px"},
    {"bad_mover_speed_huge.json", ": $.moving_obstacles[0].speed: 1e+38 px/s moves"},
    {"bad_name_empty.json", ": $.name: expected a name of 1 ... 63 bytes, got 0"},
    {"bad_name_too_long.json", ": $.name: expected a name of 1 ... 63 bytes, got 64"},
    {"bad_heading_huge.json", ": $.robots[0].heading: expected degrees in -360 ... 360, got 1e+30"},
};

static void test_tb_loader_every_bad_file_has_its_message(void **state)
{
    (void)state;
    int bad = 0;
    for (size_t i = 0; i < sizeof BAD / sizeof BAD[0]; i++) {
        char path[512], err[TB_ERR_MAX];
        snprintf(path, sizeof path, "%s/tests/data/%s", TB_SRCDIR, BAD[i].file);
        err[0] = '\0';
        const int r = tb_scenario_load(path, &sc, err, sizeof err);
        /* status 2, the expected text, the file named first, one line */
        if (r != 2 || !strstr(err, BAD[i].expect) || strncmp(err, path, strlen(path)) != 0 || strchr(err, '\n')) {
            print_error("%s: got [%s] (status %d), want [%s]\n", BAD[i].file, err, r, BAD[i].expect);
            bad++;
        }
    }
    assert_int_equal(bad, 0);
}

static void test_tb_loader_missing_file_is_status_2(void **state)
{
    (void)state;
    char err[TB_ERR_MAX];
    assert_int_equal(tb_scenario_load("/nonexistent/x.json", &sc, err, sizeof err), 2);
    assert_non_null(strstr(err, "/nonexistent/x.json: cannot read"));
}

static const char *const MAPS[] = {"fig9", "fig12a", "fig12b", "fig12c", "fig12d", "circle4", "circle8", "movers"};

static void test_tb_loader_every_map_loads(void **state)
{
    (void)state;
    for (size_t i = 0; i < sizeof MAPS / sizeof MAPS[0]; i++) {
        char path[512], err[TB_ERR_MAX] = "";
        snprintf(path, sizeof path, "%s/maps/%s.json", TB_SRCDIR, MAPS[i]);
        const int r = tb_scenario_load(path, &sc, err, sizeof err);
        if (r != 0)
            print_error("%s\n", err);
        assert_int_equal(r, 0);
        assert_string_equal(sc.name, MAPS[i]);
        assert_int_equal(sc.width_px, 880);
        assert_int_equal(sc.height_px, 880);
        assert_float_equal(sc.tick_s, 0.038f, 1e-6f);
        assert_int_equal(sc.circle, strncmp(MAPS[i], "circle", 6) == 0);
        for (int k = 0; k < sc.n_robots; k++)
            assert_float_equal(sc.robots[k].radius_px, 20.0f, 0.0f);
    }
}

static void test_tb_loader_paper_maps_have_their_shape(void **state)
{
    (void)state;
    char err[TB_ERR_MAX];
    assert_int_equal(tb_scenario_load(TB_SRCDIR "/maps/fig9.json", &sc, err, sizeof err), 0);
    assert_int_equal(sc.n_robots, 3);
    assert_int_equal(sc.n_obstacles, 7);
    for (int k = 0; k < 3; k++)
        assert_true(sc.robots[k].round_trips > 0);
    assert_int_equal(tb_scenario_load(TB_SRCDIR "/maps/fig12a.json", &sc, err, sizeof err), 0);
    assert_int_equal(sc.n_obstacles, 3);
    assert_int_equal(tb_scenario_load(TB_SRCDIR "/maps/fig12b.json", &sc, err, sizeof err), 0);
    assert_int_equal(sc.n_obstacles, 9);
    assert_int_equal(tb_scenario_load(TB_SRCDIR "/maps/circle8.json", &sc, err, sizeof err), 0);
    assert_int_equal(sc.n_robots, 8);
    for (int k = 0; k < 8; k++) { /* antipodal goal, radius 260, facing the goal */
        const tb_robot_spec *r = &sc.robots[k];
        assert_float_equal(r->start.x + r->goal.x, 880.0f, 1.0f);
        assert_float_equal(r->start.y + r->goal.y, 880.0f, 1.0f);
        const float dx = r->start.x - 440.0f, dy = r->start.y - 440.0f;
        assert_float_equal(dx * dx + dy * dy, 260.0f * 260.0f, 600.0f);
    }
}

static void expect_polygons(const char *what, const tb_scenario *m, const nspp_polygon *p, int n)
{
    if (m->n_obstacles != n)
        fail_msg("%s: %d obstacles, maps/%s.json has %d", what, n, m->name, m->n_obstacles);
    for (int i = 0; i < n; i++) {
        if (p[i].n != m->obstacles[i].n)
            fail_msg("%s: obstacle %d has %d vertices, maps/%s.json %d", what, i, p[i].n, m->name,
                     m->obstacles[i].n);
        for (int k = 0; k < p[i].n; k++)
            if (p[i].v[k].x != m->obstacles[i].v[k].x || p[i].v[k].y != m->obstacles[i].v[k].y)
                fail_msg("%s: obstacle %d vertex %d is (%d, %d), maps/%s.json (%d, %d)", what, i, k, p[i].v[k].x,
                         p[i].v[k].y, m->name, m->obstacles[i].v[k].x, m->obstacles[i].v[k].y);
    }
}

/* The C form of the paper maps (paper_maps.h and maps/NAME.h, which the planner tests,
 * bench_planner and the firmware image use) is generated from the same files by
 * tools/gen_maps.c, a second reader: it must give the loader's obstacles, corner by
 * corner, and the robots' legs. */
static void test_tb_loader_generated_maps_match_the_loader(void **state)
{
    (void)state;
    char path[512], err[TB_ERR_MAX] = "";
    for (int i = 0; i < PM_N_SCENARIOS; i++) {
        const pm_scenario *p = &pm_scenarios[i];
        snprintf(path, sizeof path, "%s/maps/%s.json", TB_SRCDIR, p->name);
        assert_int_equal(tb_scenario_load(path, &sc, err, sizeof err), 0);
        const nspp_map m = pm_map(p);
        assert_int_equal(m.bounds.x1 - m.bounds.x0, sc.width_px);
        assert_int_equal(m.bounds.y1 - m.bounds.y0, sc.height_px);
        assert_false(sc.circle);
        expect_polygons("paper_maps.h", &sc, p->obstacles, p->n_obstacles);
        assert_int_equal(p->n_legs, sc.n_robots);
        for (int k = 0; k < p->n_legs; k++) {
            assert_float_equal((float)p->leg[k][0].x, sc.robots[k].start.x, 0.0f);
            assert_float_equal((float)p->leg[k][0].y, sc.robots[k].start.y, 0.0f);
            assert_float_equal((float)p->leg[k][1].x, sc.robots[k].goal.x, 0.0f);
            assert_float_equal((float)p->leg[k][1].y, sc.robots[k].goal.y, 0.0f);
        }
    }
}

static void test_tb_loader_defaults_fill_optional_fields(void **state)
{
    (void)state;
    const char *text = "{\"world\": {\"width\": 400, \"height\": 300},"
                       " \"robots\": [{\"priority\": 1, \"radius\": 10, \"start\": [50, 50], \"goal\": [50, 250]}]}";
    char err[TB_ERR_MAX];
    assert_int_equal(tb_scenario_parse(text, strlen(text), "maps/mini.json", &sc, err, sizeof err), 0);
    assert_string_equal(sc.name, "mini");
    assert_int_equal(sc.circle, 0);
    assert_float_equal(sc.tick_s, TB_DEFAULT_TICK_S, 0.0f);
    assert_int_equal(sc.steps, TB_DEFAULT_STEPS);
    assert_float_equal(sc.robots[0].heading_deg, 90.0f, 1e-4f); /* faces its goal */
    assert_float_equal(sc.robots[0].speed_px_s, TB_DEFAULT_SPEED_PX_S, 0.0f);
    assert_int_equal(sc.robots[0].round_trips, 0);
    assert_float_equal(sc.nspp.margin_px, TB_DEFAULT_MARGIN_PX, 0.0f);
    assert_int_equal(sc.nspp.set.margin, 0);
    assert_int_equal(sc.method, TB_METHOD_NSPP);
    assert_int_equal(sc.n_obstacles, 0);
    assert_int_equal(sc.n_movers, 0);
}

static void test_tb_loader_exact_capacities_accepted(void **state)
{
    (void)state;
    /* NSPP_MAX_POLY_VERTICES vertices on a convex arc, NSPP_MAX_MOVERS movers. */
    static char text[65536];
    int k = snprintf(text, sizeof text, "{\"world\": {\"width\": 880, \"height\": 880}, \"robots\": ["
                     "{\"priority\": 1, \"radius\": 20, \"start\": [60, 60], \"goal\": [60, 820]}],"
                     " \"obstacles\": [{\"polygon\": [");
    for (int i = 0; i < NSPP_MAX_POLY_VERTICES; i++) /* parabola y = x^2/64: strictly convex */
        k += snprintf(text + k, sizeof text - (size_t)k, "%s[%d, %d]", i ? "," : "", 300 + 4 * i, 300 + (i * i) / 8);
    k += snprintf(text + k, sizeof text - (size_t)k, "]}], \"moving_obstacles\": [");
    for (int i = 0; i < NSPP_MAX_MOVERS; i++)
        k += snprintf(text + k, sizeof text - (size_t)k, "%s{\"radius\": 10, \"path\": [[200, %d], [700, %d]], \"speed\": 50}",
                      i ? "," : "", 100 + 80 * i, 100 + 80 * i);
    snprintf(text + k, sizeof text - (size_t)k, "]}");
    char err[TB_ERR_MAX] = "";
    const int r = tb_scenario_parse(text, strlen(text), "cap.json", &sc, err, sizeof err);
    if (r)
        print_error("%s\n", err);
    assert_int_equal(r, 0);
    assert_int_equal(sc.obstacles[0].n, NSPP_MAX_POLY_VERTICES);
    assert_int_equal(sc.n_movers, NSPP_MAX_MOVERS);
}

static void test_tb_loader_check_catches_overrides(void **state)
{
    (void)state;
    char err[TB_ERR_MAX];
    assert_int_equal(tb_scenario_load(TB_SRCDIR "/maps/fig12a.json", &sc, err, sizeof err), 0);
    sc.robots[3].priority = sc.robots[0].priority;
    assert_int_equal(tb_scenario_check(&sc, err, sizeof err), 2);
    assert_non_null(strstr(err, "$.robots[3].priority: 1 is already used by $.robots[0]"));
}

/* The program's path: bad input is exit code 2 and nothing is written (no frames
 * directory, no JSON), for bad files and bad options alike. */
static int cli(int argc, const char **argv)
{
    /* tb_cli_main prints messages and help; keep the test log readable. */
    fflush(stdout);
    fflush(stderr);
    const int saved_out = dup(1), saved_err = dup(2);
    FILE *null = fopen("/dev/null", "w");
    if (null) {
        dup2(fileno(null), 1);
        dup2(fileno(null), 2);
    }
    const int rc = tb_cli_main(argc, (char **)argv);
    fflush(stdout);
    fflush(stderr);
    dup2(saved_out, 1);
    dup2(saved_err, 2);
    close(saved_out);
    close(saved_err);
    if (null)
        fclose(null);
    return rc;
}

static void test_tb_loader_cli_bad_input_exit_2_writes_nothing(void **state)
{
    (void)state;
    char dir[] = "/tmp/test_tb_loader_XXXXXX";
    assert_non_null(mkdtemp(dir));
    char frames[600], json[600];
    snprintf(frames, sizeof frames, "%s/frames", dir);
    snprintf(json, sizeof json, "%s/run.json", dir);
    for (size_t i = 0; i < sizeof BAD / sizeof BAD[0]; i++) {
        char path[512];
        snprintf(path, sizeof path, "%s/tests/data/%s", TB_SRCDIR, BAD[i].file);
        const char *argv[] = {"testbed", path, "--frames", frames, "--json", json};
        assert_int_equal(cli(6, argv), 2);
        struct stat st;
        assert_int_not_equal(stat(frames, &st), 0);
        assert_int_not_equal(stat(json, &st), 0);
    }
    const char *opts[][4] = {
        {"testbed", TB_SRCDIR "/maps/fig9.json", "--every", "x"},
        {"testbed", TB_SRCDIR "/maps/fig9.json", "--method", "astar"},
        {"testbed", TB_SRCDIR "/maps/fig9.json", "--bogus", "1"},
        {"testbed", TB_SRCDIR "/maps/fig9.json", "--steps", "-3"},
        {"testbed", TB_SRCDIR "/maps/circle4.json", "--seed", "-1"},
        {"testbed", "--json", json, NULL},
    };
    for (size_t i = 0; i < sizeof opts / sizeof opts[0]; i++) {
        const int argc = opts[i][3] ? 4 : 3;
        assert_int_equal(cli(argc, opts[i]), 2);
        struct stat st;
        assert_int_not_equal(stat(json, &st), 0);
    }
    rmdir(dir);
}

/* A file of exactly TB_SCENARIO_MAX_BYTES (64 MiB) loads; one byte more is refused
 * (the reader called a file of exactly the limit "larger than 64 MiB"). */
static void test_tb_loader_regress_size_limit_is_inclusive(void **state)
{
    (void)state;
    char path[] = "/tmp/test_tb_loader_big_XXXXXX";
    const int fd = mkstemp(path);
    assert_true(fd >= 0);
    FILE *f = fdopen(fd, "wb");
    assert_non_null(f);
    FILE *src = fopen(TB_SRCDIR "/maps/fig9.json", "rb");
    assert_non_null(src);
    static char buf[1 << 16];
    size_t n = fread(buf, 1, sizeof buf, src), total = n;
    fclose(src);
    assert_true(n > 0 && n < sizeof buf);
    assert_int_equal(fwrite(buf, 1, n, f), n);
    memset(buf, ' ', sizeof buf);
    const size_t limit = 64u << 20;
    while (total < limit) {
        const size_t k = limit - total < sizeof buf ? limit - total : sizeof buf;
        assert_int_equal(fwrite(buf, 1, k, f), k);
        total += k;
    }
    assert_int_equal(fflush(f), 0);
    char err[TB_ERR_MAX] = "";
    assert_int_equal(tb_scenario_load(path, &sc, err, sizeof err), 0);
    assert_int_equal(fputc(' ', f), ' ');
    assert_int_equal(fclose(f), 0);
    assert_int_equal(tb_scenario_load(path, &sc, err, sizeof err), 2);
    assert_non_null(strstr(err, ": larger than 64 MiB"));
    unlink(path);
}

/* What reaches stderr is one line of text: C1 controls (U+009B is a terminal's CSI) and
 * bytes cut out of a UTF-8 sequence are shown as '?', like C0 controls; a file name
 * longer than the scenario keeps is refused, not cut. */
static void test_tb_loader_messages_are_plain_text(void **state)
{
    (void)state;
    char err[TB_ERR_MAX];
    static const char c1[] = "{\"\\u009b31mred\": 1}";
    assert_int_equal(tb_scenario_parse(c1, strlen(c1), "c1.json", &sc, err, sizeof err), 2);
    assert_non_null(strstr(err, "c1.json: $.??31mred: unknown field"));
    /* A 41-byte string of two-byte letters, cut at 40 bytes by "got \"...\"": the half
     * letter at the cut becomes '?'. */
    char cut[256];
    char word[64] = "a";
    for (int k = 0; k < 20; k++)
        strcat(word, "\xc3\xa9");
    snprintf(cut, sizeof cut, "{\"world\": {\"width\": 100, \"height\": 100, \"shape\": \"%s\"}}", word);
    assert_int_equal(tb_scenario_parse(cut, strlen(cut), "cut.json", &sc, err, sizeof err), 2);
    assert_non_null(strstr(err, "cut.json: $.world.shape: expected"));
    for (const unsigned char *u = (const unsigned char *)err; *u; u++)
        assert_true(*u >= 0x20 && *u != 0x7f);
    assert_null(strstr(err, "\xc3\""));  /* no half letter before the closing quote */
    char longname[400];
    memset(longname, 'x', sizeof longname - 1);
    longname[sizeof longname - 1] = '\0';
    static const char ok[] = "{}";
    assert_int_equal(tb_scenario_parse(ok, 2, longname, &sc, err, sizeof err), 2);
    assert_non_null(strstr(err, "file name longer than 255 bytes"));
}

/* Length limits of the command line are exit 2 with one line, never a cut path that
 * is then used (an --out of 1 024 characters was cut to 1 023 and written to). */
static void test_tb_loader_cli_regress_long_paths_exit_2(void **state)
{
    (void)state;
    /* /tmp/tb_loader_long_PID/ddd.../ddd...: components of 99 characters, 1 100 in all. */
    char top[64], longdir[1101];
    snprintf(top, sizeof top, "/tmp/tb_loader_long_%d", (int)getpid());
    size_t at = (size_t)snprintf(longdir, sizeof longdir, "%s", top);
    while (at < sizeof longdir - 1) {
        longdir[at] = (at % 100 == 0) ? '/' : 'd';
        at++;
    }
    longdir[at] = '\0';
    const char *out[] = {"testbed", TB_SRCDIR "/maps/circle4.json", "--sweep", "--no-pictures", "--out", longdir};
    assert_int_equal(cli(6, out), 2);
    const char *fr[] = {"testbed", TB_SRCDIR "/maps/circle4.json", "--frames", longdir};
    assert_int_equal(cli(4, fr), 2);
    const char *mg[] = {"testbed", TB_SRCDIR "/maps/circle4.json", "--merge", longdir};
    assert_int_equal(cli(4, mg), 2);
    const char *empty[] = {"testbed", TB_SRCDIR "/maps/circle4.json", "--sweep", "--out", ""};
    assert_int_equal(cli(5, empty), 2);
    struct stat st;
    assert_int_not_equal(stat(top, &st), 0); /* nothing made under any cut of it */
    longdir[300] = '\0'; /* a scenario path longer than 255 characters */
    const char *file[] = {"testbed", longdir};
    assert_int_equal(cli(2, file), 2);
}

static void test_tb_loader_cli_help_and_version_exit_0(void **state)
{
    (void)state;
    const char *h[] = {"testbed", "--help"};
    const char *v[] = {"testbed", "--version"};
    assert_int_equal(cli(2, h), 0);
    assert_int_equal(cli(2, v), 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tb_loader_every_bad_file_has_its_message),
        cmocka_unit_test(test_tb_loader_missing_file_is_status_2),
        cmocka_unit_test(test_tb_loader_every_map_loads),
        cmocka_unit_test(test_tb_loader_paper_maps_have_their_shape),
        cmocka_unit_test(test_tb_loader_generated_maps_match_the_loader),
        cmocka_unit_test(test_tb_loader_defaults_fill_optional_fields),
        cmocka_unit_test(test_tb_loader_exact_capacities_accepted),
        cmocka_unit_test(test_tb_loader_check_catches_overrides),
        cmocka_unit_test(test_tb_loader_cli_bad_input_exit_2_writes_nothing),
        cmocka_unit_test(test_tb_loader_regress_size_limit_is_inclusive),
        cmocka_unit_test(test_tb_loader_messages_are_plain_text),
        cmocka_unit_test(test_tb_loader_cli_regress_long_paths_exit_2),
        cmocka_unit_test(test_tb_loader_cli_help_and_version_exit_0),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
