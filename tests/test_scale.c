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

/* The 2 000 px warehouse with as many robots as the build holds (an even number, at
 * least 2) in `fleet`, planning in 300 px windows; *def is the fleet's def (its robots
 * stay valid after the call). Returns the robot count. */
static int init_window_fleet(nspp_fleet_def *def)
{
    wh_make_floor(2000, &wh);
    static nspp_robot_def rd[NSPP_MAX_ROBOTS];
    const int N = wh_make_robots(&wh, NSPP_MAX_ROBOTS - NSPP_MAX_ROBOTS % 2, rd);
    assert_true(N >= 2);
    *def = nspp_fleet_def_default();
    def->map = &wh.map;
    def->robots = rd;
    def->n_robots = N;
    def->planner.window_px = 300.0f;
    assert_int_equal(nspp_fleet_init(&fleet, def), NSPP_OK);
    return N;
}

/* docs/scale.md#shared-roadmap: the fleet's agents of one radius read one roadmap, built
 * by the first; it is the roadmap a planner of their def builds on its own. */
static void test_scale_fleet_shares_one_roadmap(void **state)
{
    (void)state;
    nspp_fleet_def def;
    const int N = init_window_fleet(&def);
    const nspp_planner *p0 = &fleet.agents[0].planner;
    assert_true(p0->rm.n_nodes > 0);
    assert_null(p0->def.roadmap); /* the first builds it */
    for (int i = 1; i < N; i++) {
        const nspp_planner *p = &fleet.agents[i].planner;
        assert_ptr_equal(p->def.roadmap, &p0->rm); /* the others read it: no copy */
        assert_ptr_equal(p->rm.pt, p0->rm.pt);
        assert_ptr_equal(p->rm.adj, p0->rm.adj);
        assert_int_equal(p->rm.n_nodes, p0->rm.n_nodes);
    }
    /* A planner of the same def alone builds the same roadmap. */
    static nspp_planner alone;
    nspp_planner_def pd = fleet.agents[1].planner.def;
    pd.roadmap = NULL;
    assert_int_equal(nspp_planner_init(&alone, &pd, &wh.map), NSPP_OK);
    assert_int_equal(alone.rm.n_nodes, p0->rm.n_nodes);
    assert_int_equal(alone.rm.n_links, p0->rm.n_links);
    for (int k = 0; k < p0->rm.n_nodes; k++) {
        assert_int_equal(alone.rm.pt[k].x, p0->rm.pt[k].x);
        assert_int_equal(alone.rm.pt[k].y, p0->rm.pt[k].y);
    }
    for (int k = 0; k < 2 * p0->rm.n_links; k++)
        assert_int_equal(alone.rm.adj[k], p0->rm.adj[k]);
    /* The paper's planner has no roadmap to share. */
    def.planner.window_px = 0.0f;
    def.n_robots = 2;
    assert_int_equal(nspp_fleet_init(&fleet, &def), NSPP_OK);
    assert_int_equal(fleet.agents[1].planner.rm.n_nodes, 0);
    assert_null(fleet.agents[1].planner.def.roadmap);
}

/* docs/scale.md#shared-static-layer: the later agents of a radius plan on a view of the
 * first agent's static layer (its grid's words and its static sites, no copy), and plan
 * what a planner that built its own plans, point for point. */
static void test_scale_fleet_shares_the_static_layer(void **state)
{
    (void)state;
    nspp_fleet_def def;
    const int N = init_window_fleet(&def);
    const nspp_planner *p0 = &fleet.agents[0].planner;
    assert_null(p0->def.floor); /* the first builds it */
    int32_t nw0 = 0;
    const uint32_t *w0 = nspp_grid_static_words(&p0->grid, &nw0);
    assert_ptr_equal(fleet.floor[0].words, w0);
    assert_ptr_equal(fleet.floor[0].site, p0->sites);
    for (int i = 1; i < N; i++) {
        const nspp_planner *p = &fleet.agents[i].planner;
        assert_ptr_equal(p->def.floor, &fleet.floor[0]);
        int32_t nw = 0;
        assert_ptr_equal(nspp_grid_static_words(&p->grid, &nw), w0); /* agent 0's words, in place */
        assert_int_equal(nw, nw0);
        assert_int_equal(p->n_static_sites, p0->n_static_sites);
        assert_null(fleet.floor[i].words); /* nobody plans on theirs */
    }
    /* Agent N-1's planner against one of the same def that built everything itself. */
    static nspp_planner alone;
    nspp_planner *pl = &fleet.agents[N - 1].planner;
    nspp_planner_def pd = pl->def;
    pd.roadmap = NULL;
    pd.floor = NULL;
    assert_int_equal(nspp_planner_init(&alone, &pd, &wh.map), NSPP_OK);
    int same = 0, spliced = 0, windowed = 0;
    for (int k = 0; k < 24; k++) {
        const int a = k % wh.n_aisles, b = (k * 7 + 3) % wh.n_aisles;
        /* Even k: across the floor (spliced); odd k: 280 px east, one aisle down (windowed). */
        const nspp_point s0 = {60 + 37 * k % 900, wh.aisle_y[a]};
        const nspp_point g0 = k % 2 == 0 ? (nspp_point){1940 - 53 * k % 900, wh.aisle_y[b]}
                                         : (nspp_point){s0.x + 280, wh.aisle_y[(a + 1) % wh.n_aisles]};
        const nspp_disk d[2] = {{{(float)s0.x + 90.0f, (float)s0.y}, 20.0f}, {{(float)g0.x - 150.0f, (float)g0.y - 40.0f}, 20.0f}};
        const nspp_view v = {d, k % 3, NULL};
        nspp_path pa, pb;
        const nspp_status sa = nspp_planner_plan(&alone, &v, s0, g0, &pa);
        assert_int_equal(nspp_planner_plan(pl, &v, s0, g0, &pb), sa);
        assert_int_equal(nspp_planner_stats_get(pl)->spliced, nspp_planner_stats_get(&alone)->spliced);
        if (sa != NSPP_OK)
            continue;
        same++;
        spliced += nspp_planner_stats_get(&alone)->spliced;
        windowed += !nspp_planner_stats_get(&alone)->spliced && nspp_planner_stats_get(&alone)->windowed;
        assert_int_equal(pb.n, pa.n);
        assert_memory_equal(pb.p, pa.p, sizeof pa.p[0] * (size_t)pa.n);
    }
    printf("  shared static layer: %d of 24 legs the same path point for point (%d spliced, %d windowed)\n", same,
           spliced, windowed);
    assert_true(same >= 20 && spliced >= 8 && windowed >= 4);
    /* A window that covers the floor: the paper's full diagram on the shared static layer,
     * the path of the paper's planner (no window) point for point. */
    def.planner.window_px = 2000.0f;
    def.n_robots = 2;
    assert_int_equal(nspp_fleet_init(&fleet, &def), NSPP_OK);
    pl = &fleet.agents[1].planner;
    assert_ptr_equal(pl->def.floor, &fleet.floor[0]);
    pd = nspp_planner_def_default();
    assert_int_equal(nspp_planner_init(&alone, &pd, &wh.map), NSPP_OK);
    int full = 0;
    for (int k = 0; k < 6; k++) {
        const nspp_point s0 = {60, wh.aisle_y[k]}, g0 = {1940, wh.aisle_y[wh.n_aisles - 1 - k]};
        const nspp_disk d[1] = {{{400.0f, (float)wh.aisle_y[k]}, 20.0f}};
        const nspp_view v = {d, k % 2, NULL};
        nspp_path pa, pb;
        const nspp_status sa = nspp_planner_plan(&alone, &v, s0, g0, &pa);
        assert_int_equal(sa, NSPP_OK);
        assert_int_equal(nspp_planner_plan(pl, &v, s0, g0, &pb), sa);
        assert_false(nspp_planner_stats_get(pl)->windowed);
        full += !nspp_planner_stats_get(pl)->straight;
        assert_int_equal(pb.n, pa.n);
        assert_memory_equal(pb.p, pa.p, sizeof pa.p[0] * (size_t)pa.n);
    }
    assert_true(full >= 4);
}

/* docs/scale.md#views-bounded-by-relevance: an agent with a window, peers near it and far
 * from it. With the bounded view it plans around the near ones only, and its plan is the
 * one it makes around every peer (those far away cannot reach its window); a window that
 * covers the floor keeps every peer. */
static nspp_agent ag_bounded, ag_every;

static int view_after_one_step(nspp_agent *a, bool bounded, float window_px, nspp_vec start, nspp_vec goal,
                               const nspp_peer_msg *peers, int n_peers)
{
    nspp_agent_def d = nspp_agent_def_default();
    d.robot = (nspp_robot_def){NSPP_MAX_ROBOTS, 20.0f, start, goal, 0.0f, 100.0f, 0, 0.0f};
    d.planner.window_px = window_px;
    d.bounded_view = bounded;
    assert_int_equal(nspp_agent_init(a, &d, &wh.map), NSPP_OK);
    for (int k = 0; k < n_peers; k++)
        assert_int_equal(nspp_agent_receive(a, &peers[k], 0.0f), NSPP_OK);
    nspp_agent_input in = {0.0f, 0.038f, start, 0.0f, NULL, 0};
    nspp_wheels w;
    assert_int_equal(nspp_agent_step(a, &in, &w), NSPP_OK);
    static nspp_disk disks[NSPP_MAX_DISKS];
    return nspp_agent_view(a, disks, NSPP_MAX_DISKS);
}

static void test_scale_bounded_view_keeps_the_plan_of_the_full_view(void **state)
{
    (void)state;
    wh_make_floor(2000, &wh);
    /* The robot in the west wall aisle, legs along it (short: inside the window) and
     * across the floor (long: spliced). */
    const nspp_vec start = {60.0f, (float)wh.aisle_y[4]};
    const nspp_vec goals[2] = {{60.0f, (float)wh.aisle_y[6]}, {1940.0f, (float)wh.aisle_y[2]}};
    /* Higher peers: two in its aisle near it, the rest far in the east wall aisle. */
    static nspp_peer_msg peers[NSPP_MAX_ROBOTS];
    int n = 0, near = 0;
    const float ys[] = {(float)wh.aisle_y[3], (float)wh.aisle_y[5]};
    for (int k = 0; k < 2 && n < NSPP_MAX_ROBOTS - 1; k++, n++, near++)
        peers[n] = (nspp_peer_msg){n + 1, 0.0f, {60.0f, ys[k]}, 0.0f, 0.0f, 0.0f, 20.0f, NSPP_ROBOT_DRIVING, false, 0, 0, 0.0f};
    for (int k = 0; k < 5 && n < NSPP_MAX_ROBOTS - 1; k++, n++)
        peers[n] = (nspp_peer_msg){n + 1, 0.0f, {1940.0f, (float)wh.aisle_y[(5 + k) % wh.n_aisles]}, 0.0f, 0.0f, 0.0f, 20.0f,
                                   NSPP_ROBOT_DRIVING, false, 0, 0, 0.0f};
    for (int g = 0; g < 2; g++) {
        const int vb = view_after_one_step(&ag_bounded, true, 400.0f, start, goals[g], peers, n);
        const int ve = view_after_one_step(&ag_every, false, 400.0f, start, goals[g], peers, n);
        printf("  leg %s: bounded view %d disks, every peer %d; path %d points, %s\n", g ? "across" : "along", vb, ve,
               ag_bounded.path.n, nspp_planner_stats_get(&ag_bounded.planner)->spliced ? "spliced" : "windowed");
        assert_int_equal(ve, n);
        assert_int_equal(vb, near);
        assert_true(nspp_planner_stats_get(&ag_bounded.planner)->windowed);
        assert_int_equal(nspp_planner_stats_get(&ag_bounded.planner)->spliced, g == 1);
        assert_int_equal(ag_bounded.plan_status, NSPP_OK);
        assert_int_equal(ag_bounded.plan_status, ag_every.plan_status);
        assert_int_equal(ag_bounded.path.n, ag_every.path.n);
        assert_true(ag_bounded.path.n >= 2);
        for (int k = 0; k < ag_bounded.path.n; k++) {
            assert_int_equal(ag_bounded.path.p[k].x, ag_every.path.p[k].x);
            assert_int_equal(ag_bounded.path.p[k].y, ag_every.path.p[k].y);
        }
    }
    /* A window that covers the floor: every peer is relevant. */
    assert_int_equal(view_after_one_step(&ag_bounded, true, 4000.0f, start, goals[1], peers, n), n);
    /* No window (the paper): every peer. */
    assert_int_equal(view_after_one_step(&ag_bounded, true, 0.0f, start, goals[1], peers, n), n);
}

/* 16 robots crossing the 2 000 px floor with a 300 px window, the shared roadmap and the
 * bounded view (the 128-robot floor is in make bench-scale: minutes, not seconds). */
static void test_scale_warehouse_fleet_16_bounded_no_overlap_all_arrive(void **state)
{
    (void)state;
    run_warehouse(2000, 16, 300.0f, 4000);
}

/* docs/paper.md#stuck-leg-window. The west wall aisle of the 2 000 px floor full of parked
 * robots (both slots of every aisle down to 960, the outer one below), the outer slot of
 * the aisle at 780 free, and the lowest robot sent there from just below the rack row
 * 300 px south-east of it (the 8 000 px floor's robot 110 of 128). Its goal is 318 px away,
 * so its plans are spliced, and both ways in (the aisle past the parked robot at (90, 780),
 * the wall aisle past the pair at 960) are closed just beyond the window: each spliced
 * route keeps the static clearance only there, and the two took turns as the window moved
 * with the robot, which turned back and forth in place for ever (built with
 * -DNSPP_AGENT_STUCK_WINDOW=0: still turning after 3 000 ticks). With the rule it plans in
 * the leg's window after 6 s, finds no route, names a parked robot, which steps aside:
 * every robot ends at its goal, parked, with no overlap. */
static void test_scale_stuck_beside_parked_robots_plans_the_leg_window(void **state)
{
    (void)state;
    wh_make_floor(2000, &wh);
    static nspp_robot_def rd[NSPP_MAX_ROBOTS];
    const int Y = 780;
    int n = 0;
    for (int a = 0; a < wh.n_aisles; a++)
        for (int c = 0; c < 2; c++) {
            const int y = wh.aisle_y[a];
            if ((y == Y && c == 0) || (c == 1 && y > Y + 180))
                continue;
            const nspp_vec at = {c == 0 ? 30.0f : 90.0f, (float)y};
            rd[n] = (nspp_robot_def){n + 1, 20.0f, at, at, 0.0f, 100.0f, 0, 0.0f};
            n++;
        }
    const int who = n;
    rd[n] = (nspp_robot_def){n + 1, 20.0f, {347.61f, (float)Y + 301.35f}, {30.0f, (float)Y}, -3.0849f, 100.0f, 0, 0.0f};
    n++;
    assert_true(n <= NSPP_MAX_ROBOTS);
    nspp_fleet_def def = nspp_fleet_def_default();
    def.map = &wh.map;
    def.robots = rd;
    def.n_robots = n;
    def.planner.window_px = 300.0f;
    assert_int_equal(nspp_fleet_init(&fleet, &def), NSPP_OK);
    static nspp_wheels w[NSPP_MAX_ROBOTS];
    float min_gap = INFINITY, min_rack = INFINITY;
    int t = 0, leg_window = 0;
    for (; t < 3000 && !nspp_fleet_done(&fleet); t++) {
        assert_int_equal(nspp_fleet_step(&fleet, 0.038f, w), NSPP_OK);
        const nspp_agent *ag = nspp_fleet_agent(&fleet, who);
        const nspp_planner_stats *ps = nspp_planner_stats_get(&ag->planner);
        /* A plan of its long leg made in the leg's window, not spliced. */
        leg_window += ag->noprog_s >= 2.0f * ag->def.stall_s && ps->windowed && !ps->spliced;
        nspp_fleet_integrate(&fleet, w, 0.038f);
        for (int i = 0; i < n; i++) {
            const nspp_robot *a = nspp_fleet_robot(&fleet, i);
            min_rack = fminf(min_rack, nspp_gvd_static_clearance(&wh.map, a->pos) - a->def.radius_px);
            for (int j = i + 1; j < n; j++) {
                const nspp_robot *b = nspp_fleet_robot(&fleet, j);
                min_gap = fminf(min_gap, hypotf(a->pos.x - b->pos.x, a->pos.y - b->pos.y) - a->def.radius_px - b->def.radius_px);
            }
        }
    }
    int asides = 0;
    for (int i = 0; i < n; i++)
        asides += nspp_fleet_agent(&fleet, i)->asides;
    printf("  stuck beside parked robots: %d robots, %d ticks, done %d, %d plans in the leg's window, %d steps aside, "
           "min robot gap %.2f px, min rack clearance %.2f px\n",
           n, t, (int)nspp_fleet_done(&fleet), leg_window, asides, (double)min_gap, (double)min_rack);
    assert_true(nspp_fleet_done(&fleet));
    for (int i = 0; i < n; i++) {
        const nspp_robot *r = nspp_fleet_robot(&fleet, i);
        assert_true(hypotf(r->pos.x - rd[i].goal.x, r->pos.y - rd[i].goal.y) <= fleet.agents[i].def.arrive_tol_px);
    }
    assert_true(leg_window > 0);
    assert_true(asides >= 1);
    assert_true(min_gap >= 0.0f);
    assert_true(min_rack >= 0.0f);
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
        cmocka_unit_test(test_scale_warehouse_fleet_16_bounded_no_overlap_all_arrive),
        cmocka_unit_test(test_scale_fleet_shares_one_roadmap),
        cmocka_unit_test(test_scale_fleet_shares_the_static_layer),
        cmocka_unit_test(test_scale_bounded_view_keeps_the_plan_of_the_full_view),
        cmocka_unit_test(test_scale_stuck_beside_parked_robots_plans_the_leg_window),
        cmocka_unit_test(test_scale_floor_beyond_the_sites_capacity_names_it),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
