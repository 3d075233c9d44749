/* Baselines on mapped floors (testbed/baselines*.c): ORCA's obstacle half-planes at
 * their boundaries, the global routes against the dilated obstacles, WHCA's
 * reservation table, and every baseline on Fig. 12b on the kinematic integrator. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <string.h>

#include <nspp/control.h>
#include <nspp/geom.h>

#include "baselines.h"
#include "scenario.h"

#define TICK 0.038f

/* ---------------------------------------------------------------- helpers */
static float seg_dist(nspp_vec p, nspp_vec a, nspp_vec b)
{
    return nspp_geom_dist_point_segment(p, a, b);
}

/* Smallest distance over t in [0, tau] of p + v t to the segment a-b (sampled finely:
 * the oracle, independent of the geometry under test). */
static float sweep_dist(nspp_vec p, nspp_vec v, float tau, nspp_vec a, nspp_vec b)
{
    float d = 1e30f;
    for (int k = 0; k <= 400; k++) {
        const float t = tau * (float)k / 400.0f;
        d = fminf(d, seg_dist((nspp_vec){p.x + v.x * t, p.y + v.y * t}, a, b));
    }
    return d;
}

static bool allowed(const tb_halfplane *h, int n, nspp_vec v, float eps)
{
    for (int k = 0; k < n; k++)
        if ((v.x - h[k].point.x) * h[k].normal.x + (v.y - h[k].point.y) * h[k].normal.y < -eps)
            return false;
    return true;
}

/* ---------------------------------------------------------------- ORCA obstacles */
/* A disk beside a wall, at distances from touching to well clear, with current
 * velocities all round: every allowed velocity held for tau keeps the disk out of the
 * wall (the oracle samples the motion), zero is always allowed, and a velocity on the
 * boundary of the half-plane grazes the wall at worst. */
static void test_tb_baselines_obstacle_halfplane_wall(void **state)
{
    (void)state;
    const tb_edge wall = {{0.0f, 0.0f}, {400.0f, 0.0f}};
    const float R = 22.0f, tau = 1.0f, vmax = 100.0f;
    const float gaps[] = {22.0f, 22.5f, 25.0f, 40.0f, 80.0f, 110.0f};
    const float xs[] = {-30.0f, 0.0f, 200.0f, 400.0f, 430.0f};
    int checked = 0;
    for (size_t gi = 0; gi < sizeof gaps / sizeof gaps[0]; gi++)
        for (size_t xi = 0; xi < sizeof xs / sizeof xs[0]; xi++)
            for (int vk = 0; vk < 16; vk++) {
                const nspp_vec pos = {xs[xi], gaps[gi]};
                if (seg_dist(pos, wall.a, wall.b) <= R)
                    continue;
                const float va = 2.0f * NSPP_PI * (float)vk / 16.0f;
                const nspp_vec vel = {80.0f * cosf(va), 80.0f * sinf(va)};
                tb_halfplane h[4];
                const int n = tb_orca_obstacle_halfplanes(pos, vel, R, vmax, tau, &wall, 1, h, 4);
                assert_int_equal(n, seg_dist(pos, wall.a, wall.b) <= vmax * tau + R ? 1 : 0);
                if (n == 0)
                    continue;
                assert_true(allowed(h, n, (nspp_vec){0.0f, 0.0f}, 1e-3f));
                for (int a = 0; a < 48; a++)
                    for (int s = 1; s <= 10; s++) {
                        const float ang = 2.0f * NSPP_PI * (float)a / 48.0f;
                        const nspp_vec v = {vmax * 0.1f * (float)s * cosf(ang), vmax * 0.1f * (float)s * sinf(ang)};
                        if (!allowed(h, n, v, 0.0f))
                            continue;
                        assert_true(sweep_dist(pos, v, tau, wall.a, wall.b) >= R - 0.05f);
                        checked++;
                    }
                /* On the boundary: the line's own point grazes the capsule at worst. */
                assert_true(sweep_dist(pos, h[0].point, tau, wall.a, wall.b) >= R - 0.05f);
            }
    assert_true(checked > 1000);
}

/* Inside the margin already (closer than R): nothing towards the wall is allowed,
 * sliding along it and leaving it are. */
static void test_tb_baselines_obstacle_halfplane_inside(void **state)
{
    (void)state;
    const tb_edge wall = {{0.0f, 0.0f}, {400.0f, 0.0f}};
    tb_halfplane h[2];
    const nspp_vec pos = {200.0f, 15.0f};
    assert_int_equal(tb_orca_obstacle_halfplanes(pos, (nspp_vec){0.0f, -50.0f}, 22.0f, 100.0f, 1.0f, &wall, 1, h, 2),
                     1);
    assert_false(allowed(h, 1, (nspp_vec){0.0f, -1.0f}, 0.0f));
    assert_false(allowed(h, 1, (nspp_vec){60.0f, -5.0f}, 0.0f));
    assert_true(allowed(h, 1, (nspp_vec){100.0f, 0.0f}, 1e-4f));
    assert_true(allowed(h, 1, (nspp_vec){0.0f, 30.0f}, 0.0f));
}

/* The LP keeps obstacle lines hard: agent lines that push into the wall lose. */
static void test_tb_baselines_orca_hard_lines_win(void **state)
{
    (void)state;
    const tb_edge wall = {{0.0f, 0.0f}, {400.0f, 0.0f}};
    const nspp_vec pos = {200.0f, 30.0f};
    tb_halfplane h[4];
    int n = tb_orca_obstacle_halfplanes(pos, (nspp_vec){0.0f, 0.0f}, 22.0f, 100.0f, 1.0f, &wall, 1, h, 4);
    assert_int_equal(n, 1);
    /* Two robot lines that demand v.y <= -60 (into the wall) and v.y >= 50. */
    h[n++] = (tb_halfplane){{0.0f, -60.0f}, {0.0f, -1.0f}};
    h[n++] = (tb_halfplane){{0.0f, 50.0f}, {0.0f, 1.0f}};
    nspp_vec v;
    tb_orca_solve_hard(h, n, 1, 100.0f, (nspp_vec){0.0f, -100.0f}, &v);
    assert_true(allowed(h, 1, v, 1e-3f));
    assert_true(sweep_dist(pos, v, 1.0f, wall.a, wall.b) >= 22.0f - 0.05f);
}

/* ---------------------------------------------------------------- a map in a test */
typedef struct world {
    tb_scenario sc;
    nspp_polygon polys[NSPP_MAX_OBSTACLES];
    nspp_map map;
    nspp_mover_def movers[NSPP_MAX_MOVERS];
} world;

static world g_w;

static void load_world(const char *file)
{
    char err[TB_ERR_MAX];
    assert_int_equal(tb_scenario_load(file, &g_w.sc, err, sizeof err), 0);
    for (int k = 0; k < g_w.sc.n_obstacles; k++)
        g_w.polys[k] = (nspp_polygon){g_w.sc.obstacles[k].v, g_w.sc.obstacles[k].n};
    g_w.map = (nspp_map){{0, 0, g_w.sc.width_px, g_w.sc.height_px},
                         g_w.sc.circle ? NSPP_WORLD_CIRCLE : NSPP_WORLD_RECT, g_w.polys, g_w.sc.n_obstacles};
}

static void agents_of(tb_agent *ag)
{
    memset(ag, 0, sizeof(tb_agent) * NSPP_MAX_ROBOTS);
    for (int i = 0; i < g_w.sc.n_robots; i++) {
        const tb_robot_spec *r = &g_w.sc.robots[i];
        ag[i].pos = r->start;
        ag[i].goal = r->goal;
        ag[i].heading_rad = r->heading_deg * NSPP_PI / 180.0f;
        ag[i].radius_px = r->radius_px;
        ag[i].speed_px_s = r->speed_px_s;
        ag[i].priority = r->priority;
    }
}

static void set_map(tb_baseline_state *st, tb_method m)
{
    float rad[NSPP_MAX_ROBOTS];
    char err[200];
    for (int i = 0; i < g_w.sc.n_robots; i++)
        rad[i] = g_w.sc.robots[i].radius_px;
    tb_baseline_reset(st, g_w.sc.n_robots);
    const tb_baseline_world bw = {&g_w.map, g_w.sc.nspp.margin_px, g_w.sc.nspp.cell_px, m};
    assert_int_equal(tb_baseline_set_map(st, &bw, rad, g_w.sc.n_robots, err, sizeof err), 0);
    for (int k = 0; k < g_w.sc.n_movers; k++)
        g_w.movers[k] = (nspp_mover_def){g_w.sc.movers[k].radius_px, g_w.sc.movers[k].path, g_w.sc.movers[k].n,
                                         g_w.sc.movers[k].speed_px_s};
    assert_int_equal(tb_baseline_set_movers(st, g_w.movers, g_w.sc.n_movers), 0);
}

/* Distance from p to the nearest obstacle polygon (0 inside one). */
static float obstacle_dist(nspp_vec p)
{
    float d = 1e30f;
    for (int k = 0; k < g_w.map.n_obstacles; k++)
        d = fminf(d, nspp_geom_dist_point_polygon(p, g_w.polys[k].v, g_w.polys[k].n));
    return d;
}

/* ---------------------------------------------------------------- routes */
/* Every robot's route on Fig. 12b and Fig. 9 keeps radius + margin (SDA, ROA) or the
 * steered disk's radius + margin (ORCA) from every obstacle, along every segment
 * (sampled every 0.5 px against the exact polygon distance). */
static void check_routes(const char *file, tb_method m, float radius_factor)
{
    load_world(file);
    tb_baseline_state st;
    set_map(&st, m);
    tb_agent ag[NSPP_MAX_ROBOTS];
    nspp_wheels w[NSPP_MAX_ROBOTS];
    agents_of(ag);
    tb_baseline_step(m, &st, ag, g_w.sc.n_robots, TICK, w);
    int segs = 0;
    for (int i = 0; i < g_w.sc.n_robots; i++) {
        int next = -1;
        const nspp_path *p = tb_baseline_route(&st, i, &next);
        assert_non_null(p);
        assert_true(p->n >= 2);
        assert_true(next >= 0 && next < p->n);
        assert_true(fabsf((float)p->p[p->n - 1].x - ag[i].goal.x) <= 0.5f);
        assert_true(fabsf((float)p->p[p->n - 1].y - ag[i].goal.y) <= 0.5f);
        const float need = ag[i].radius_px * radius_factor + g_w.sc.nspp.margin_px;
        for (int k = 0; k + 1 < p->n; k++) {
            const nspp_vec a = nspp_vec_of(p->p[k]), b = nspp_vec_of(p->p[k + 1]);
            const float len = hypotf(b.x - a.x, b.y - a.y);
            for (float s = 0.0f; s <= len; s += 0.5f) {
                const nspp_vec q = {a.x + (b.x - a.x) * s / len, a.y + (b.y - a.y) * s / len};
                assert_true(obstacle_dist(q) >= need - 0.75f); /* integer route points */
            }
            segs++;
        }
    }
    /* Fig. 12b and Fig. 9 block the straight lines: the routes bend. */
    assert_true(segs > g_w.sc.n_robots);
    tb_baseline_free(&st);
}

static void test_tb_baselines_route_avoids_dilated_obstacles(void **state)
{
    (void)state;
    check_routes("maps/fig12b.json", TB_METHOD_SDA, 1.0f);
    check_routes("maps/fig9.json", TB_METHOD_ROA, 1.0f);
    check_routes("maps/fig12b.json", TB_METHOD_ORCA, 1.5f);
    check_routes("maps/fig12d.json", TB_METHOD_ORCA, 1.5f);
}

/* ---------------------------------------------------------------- kinematic runs */
typedef struct kin_result {
    int arrived;
    float min_rr, min_ro; /* smallest body gaps robot-robot, robot-obstacle, px */
    float min_rm;         /* robot-mover */
    float makespan_s;
    int pairs_checked;    /* WHCA: (pair, unit) checks of planned disks */
} kin_result;

/* The planned disks of WHCA never overlap at one time step: for every pair of
 * robots with plans, at every unit of the window, and in between (closest approach of
 * the two linear motions within each unit), the centres keep the sum of the planned
 * radii; a parked robot counts as a static disk. A robot that started a round already
 * closer (it lagged) may not get closer than it was. */
static int check_reservations(const tb_baseline_state *st, const tb_agent *ag, int n)
{
    static nspp_vec plan[NSPP_MAX_ROBOTS][TB_WHCA_WINDOW + 1];
    bool has[NSPP_MAX_ROBOTS];
    float unit = 0.0f, rad[NSPP_MAX_ROBOTS];
    for (int i = 0; i < n; i++) {
        has[i] = tb_whca_plan(st, i, plan[i], &unit, &rad[i]);
        if (!has[i]) { /* parked (or not planned): a static disk */
            for (int t = 0; t <= TB_WHCA_WINDOW; t++)
                plan[i][t] = ag[i].pos;
            rad[i] = ag[i].radius_px + 10.0f;
        }
    }
    int checks = 0;
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++) {
            if (!has[i] && !has[j])
                continue;
            const float need = rad[i] + rad[j];
            const float d0 = hypotf(plan[i][0].x - plan[j][0].x, plan[i][0].y - plan[j][0].y);
            for (int t = 0; t < TB_WHCA_WINDOW; t++) {
                const nspp_vec a0 = {plan[i][t].x - plan[j][t].x, plan[i][t].y - plan[j][t].y};
                const nspp_vec a1 = {plan[i][t + 1].x - plan[j][t + 1].x, plan[i][t + 1].y - plan[j][t + 1].y};
                const nspp_vec dv = {a1.x - a0.x, a1.y - a0.y};
                const float vv = dv.x * dv.x + dv.y * dv.y;
                float u = vv > 1e-9f ? -(a0.x * dv.x + a0.y * dv.y) / vv : 0.0f;
                u = u < 0.0f ? 0.0f : (u > 1.0f ? 1.0f : u);
                const float d = hypotf(a0.x + dv.x * u, a0.y + dv.y * u);
                const float req = d0 < need ? fminf(need, d0 - 0.5f) : need;
                if (d < req - 0.01f)
                    print_message("pair %d %d unit %d: %.2f < %.2f\n", i, j, t, (double)d, (double)req);
                assert_true(d >= req - 0.01f);
                checks++;
            }
        }
    return checks;
}

static kin_result run_kinematic(tb_method m, int max_ticks, bool check_plans)
{
    tb_baseline_state st;
    set_map(&st, m);
    tb_agent ag[NSPP_MAX_ROBOTS];
    nspp_wheels w[NSPP_MAX_ROBOTS];
    agents_of(ag);
    const int n = g_w.sc.n_robots;
    kin_result r = {0, 1e30f, 1e30f, 1e30f, 0.0f, 0};
    for (int t = 0; t < max_ticks && r.arrived < n; t++) {
        tb_baseline_step(m, &st, ag, n, TICK, w);
        if (check_plans)
            r.pairs_checked += check_reservations(&st, ag, n);
        for (int i = 0; i < n; i++) {
            assert_true(fmaxf(fabsf(w[i].vl), fabsf(w[i].vr)) <= ag[i].speed_px_s * 1.001f);
            const nspp_vec p0 = ag[i].pos;
            nspp_control_integrate(&ag[i].pos, &ag[i].heading_rad, w[i], ag[i].radius_px, TICK);
            ag[i].vel = (nspp_vec){(ag[i].pos.x - p0.x) / TICK, (ag[i].pos.y - p0.y) / TICK};
            if (!ag[i].arrived && hypotf(ag[i].goal.x - ag[i].pos.x, ag[i].goal.y - ag[i].pos.y) <= 2.0f) {
                ag[i].arrived = true;
                ag[i].vel = (nspp_vec){0.0f, 0.0f};
                r.arrived++;
                r.makespan_s = (float)(t + 1) * TICK;
            }
            r.min_ro = fminf(r.min_ro, obstacle_dist(ag[i].pos) - ag[i].radius_px);
            for (int k = 0; k < tb_baseline_mover_count(&st); k++) {
                const nspp_disk d = tb_baseline_mover(&st, k);
                r.min_rm = fminf(r.min_rm, hypotf(ag[i].pos.x - d.c.x, ag[i].pos.y - d.c.y) - d.r - ag[i].radius_px);
            }
        }
        for (int i = 0; i < n; i++)
            for (int j = i + 1; j < n; j++)
                r.min_rr = fminf(r.min_rr, hypotf(ag[i].pos.x - ag[j].pos.x, ag[i].pos.y - ag[j].pos.y) -
                                               ag[i].radius_px - ag[j].radius_px);
    }
    tb_baseline_free(&st);
    return r;
}

/* Each baseline brings every robot of Fig. 12b home on the kinematic integrator
 * without touching an obstacle or another robot. */
static void test_tb_baselines_fig12b_kinematic_arrives(void **state)
{
    (void)state;
    load_world("maps/fig12b.json");
    const tb_method ms[] = {TB_METHOD_SDA, TB_METHOD_ROA, TB_METHOD_ORCA, TB_METHOD_WHCA};
    for (size_t k = 0; k < sizeof ms / sizeof ms[0]; k++) {
        const kin_result r = run_kinematic(ms[k], 3000, false);
        print_message("%s fig12b: arrived %d/%d makespan %.2f s, min gap robot-robot %.1f px, robot-obstacle %.1f px\n",
                      tb_method_name(ms[k]), r.arrived, g_w.sc.n_robots, (double)r.makespan_s, (double)r.min_rr,
                      (double)r.min_ro);
        assert_int_equal(r.arrived, g_w.sc.n_robots);
        assert_true(r.min_rr > 0.0f);
        assert_true(r.min_ro > 0.0f);
    }
}

/* The reservation table on the paper maps and the eight-robot circle: checked after
 * every tick (every replanning round is covered). */
static void test_tb_baselines_whca_reservations_disjoint(void **state)
{
    (void)state;
    const char *files[] = {"maps/fig12b.json", "maps/circle8.json", "maps/fig12d.json"};
    for (size_t k = 0; k < sizeof files / sizeof files[0]; k++) {
        load_world(files[k]);
        const kin_result r = run_kinematic(TB_METHOD_WHCA, 1500, true);
        assert_int_equal(r.arrived, g_w.sc.n_robots);
        assert_true(r.pairs_checked > 10000);
    }
}

/* The moving obstacle of maps/movers.json walks its script (it moves, back and forth
 * within its polyline) and every baseline lets it pass: all arrive, no body touches it. */
static void test_tb_baselines_movers_avoided(void **state)
{
    (void)state;
    load_world("maps/movers.json");
    assert_true(g_w.sc.n_movers == 1);
    tb_baseline_state st;
    set_map(&st, TB_METHOD_SDA);
    const nspp_point a = g_w.sc.movers[0].path[0], b = g_w.sc.movers[0].path[g_w.sc.movers[0].n - 1];
    tb_agent ag[NSPP_MAX_ROBOTS];
    nspp_wheels w[NSPP_MAX_ROBOTS];
    agents_of(ag);
    float lo = 1e30f, hi = -1e30f;
    for (int t = 0; t < 1000; t++) {
        tb_baseline_step(TB_METHOD_SDA, &st, ag, g_w.sc.n_robots, TICK, w);
        const nspp_disk d = tb_baseline_mover(&st, 0);
        assert_true(seg_dist(d.c, nspp_vec_of(a), nspp_vec_of(b)) < 0.01f);
        lo = fminf(lo, d.c.x);
        hi = fmaxf(hi, d.c.x);
    }
    assert_true(hi - lo > 0.9f * fabsf((float)b.x - (float)a.x)); /* it swept its line */
    tb_baseline_free(&st);
    const tb_method ms[] = {TB_METHOD_SDA, TB_METHOD_ROA, TB_METHOD_ORCA, TB_METHOD_WHCA};
    for (size_t k = 0; k < sizeof ms / sizeof ms[0]; k++) {
        const kin_result r = run_kinematic(ms[k], 3000, false);
        print_message("%s movers: arrived %d/%d, min gap robot-mover %.1f px\n", tb_method_name(ms[k]), r.arrived,
                      g_w.sc.n_robots, (double)r.min_rm);
        assert_int_equal(r.arrived, g_w.sc.n_robots);
        assert_true(r.min_rm > 0.0f);
    }
}

/* WHCA is deterministic: the same run twice gives the same trajectory bit for bit. */
static void test_tb_baselines_whca_deterministic(void **state)
{
    (void)state;
    load_world("maps/fig12a.json");
    const kin_result a = run_kinematic(TB_METHOD_WHCA, 2000, false);
    const kin_result b = run_kinematic(TB_METHOD_WHCA, 2000, false);
    assert_int_equal(a.arrived, b.arrived);
    assert_true(a.makespan_s == b.makespan_s && a.min_rr == b.min_rr && a.min_ro == b.min_ro);
}

/* A map over WHCA's grid capacity is refused with one line, nothing kept. */
static void test_tb_baselines_whca_capacity(void **state)
{
    (void)state;
    /* The planner takes it at 32 px cells (250 x 250); WHCA's 10 px cells would be 800 x 800. */
    static const nspp_map big = {{0, 0, 8000, 8000}, NSPP_WORLD_RECT, NULL, 0};
    tb_baseline_state st;
    tb_baseline_reset(&st, 1);
    const float rad[1] = {20.0f};
    char err[200] = "";
    const tb_baseline_world bw = {&big, 2.0f, 32, TB_METHOD_WHCA};
    assert_int_equal(tb_baseline_set_map(&st, &bw, rad, 1, err, sizeof err), -1);
    assert_non_null(strstr(err, "capacity"));
    assert_null(st.ext);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tb_baselines_obstacle_halfplane_wall),
        cmocka_unit_test(test_tb_baselines_obstacle_halfplane_inside),
        cmocka_unit_test(test_tb_baselines_orca_hard_lines_win),
        cmocka_unit_test(test_tb_baselines_route_avoids_dilated_obstacles),
        cmocka_unit_test(test_tb_baselines_fig12b_kinematic_arrives),
        cmocka_unit_test(test_tb_baselines_whca_reservations_disjoint),
        cmocka_unit_test(test_tb_baselines_movers_avoided),
        cmocka_unit_test(test_tb_baselines_whca_deterministic),
        cmocka_unit_test(test_tb_baselines_whca_capacity),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
