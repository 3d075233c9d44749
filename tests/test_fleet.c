#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <nspp/fleet.h>
#include <nspp/geom.h>

#define TICK 0.038f
/* Literal-rule runs never finish: cut them at 30 s of simulated time. */
#define STRICT_STEPS 800

/* The fleet is large (planners): static storage, one at a time. */
static nspp_fleet g_fleet;
static nspp_wheels g_out[NSPP_MAX_ROBOTS];

static nspp_vec V(float x, float y)
{
    nspp_vec v = {x, y};
    return v;
}

static nspp_robot_def R(int prio, float sx, float sy, float gx, float gy)
{
    nspp_robot_def r;
    memset(&r, 0, sizeof r);
    r.priority = prio;
    r.radius_px = 20.0f;
    r.start = V(sx, sy);
    r.goal = V(gx, gy);
    r.heading_rad = atan2f(gy - sy, gx - sx);
    r.speed_px_s = 100.0f;
    r.round_trips = 0;
    return r;
}

static const nspp_map k_empty = {{0, 0, 880, 880}, NSPP_WORLD_RECT, NULL, 0};
static const nspp_map k_circle = {{0, 0, 880, 880}, NSPP_WORLD_CIRCLE, NULL, 0};

/* fig9-like layout: seven obstacles in 880 x 880 (the paper's Fig. 9 has seven; these are ours). */
static const nspp_point k_o1[] = {{200, 150}, {330, 150}, {330, 260}, {200, 260}};
static const nspp_point k_o2[] = {{520, 120}, {660, 160}, {600, 250}};
static const nspp_point k_o3[] = {{140, 420}, {260, 380}, {300, 480}, {180, 530}};
static const nspp_point k_o4[] = {{400, 360}, {500, 360}, {500, 500}, {400, 500}};
static const nspp_point k_o5[] = {{620, 400}, {740, 360}, {760, 470}, {650, 500}};
static const nspp_point k_o6[] = {{230, 640}, {380, 640}, {380, 720}, {300, 720}, {300, 690}, {230, 690}};
static const nspp_point k_o7[] = {{540, 620}, {660, 600}, {690, 720}, {560, 740}};
static const nspp_polygon k_fig9_obs[7] = {{k_o1, 4}, {k_o2, 3}, {k_o3, 4}, {k_o4, 4}, {k_o5, 4}, {k_o6, 6}, {k_o7, 4}};
static const nspp_map k_fig9 = {{0, 0, 880, 880}, NSPP_WORLD_RECT, k_fig9_obs, 7};

typedef struct run_result {
    int steps;
    bool done;
    float min_gap;          /* min over time and pairs of centre distance - sum of radii */
    float min_obs_gap;      /* min over time of distance to an obstacle / boundary - radius */
    float len[NSPP_MAX_ROBOTS];
    int yields, sector_waits, route_waits;
} run_result;

static float boundary_gap(const nspp_map *m, nspp_vec c, float r)
{
    const float x0 = (float)m->bounds.x0, y0 = (float)m->bounds.y0;
    const float x1 = (float)m->bounds.x1, y1 = (float)m->bounds.y1;
    float g;
    if (m->shape == NSPP_WORLD_CIRCLE) {
        const float R = 0.5f * fminf(x1 - x0, y1 - y0);
        g = R - hypotf(c.x - 0.5f * (x0 + x1), c.y - 0.5f * (y0 + y1)) - r;
    } else {
        g = fminf(fminf(c.x - x0, x1 - c.x), fminf(c.y - y0, y1 - c.y)) - r;
    }
    for (int k = 0; k < m->n_obstacles; k++)
        g = fminf(g, nspp_geom_dist_point_polygon(c, m->obstacles[k].v, m->obstacles[k].n) - r);
    return g;
}

/* Run a fleet on the kinematic integrator until done or max_steps. trail (optional):
 * robot `trail_robot`'s positions per step. */
static run_result run(nspp_fleet *f, int max_steps, int trail_robot, nspp_vec *trail, int trail_max, int *trail_n)
{
    run_result res;
    memset(&res, 0, sizeof res);
    res.min_gap = 1e9f;
    res.min_obs_gap = 1e9f;
    const int n = nspp_fleet_count(f);
    if (trail_n)
        *trail_n = 0;
    for (int s = 0; s < max_steps; s++) {
        if (nspp_fleet_done(f)) {
            res.done = true;
            break;
        }
        assert_int_equal(nspp_fleet_step(f, TICK, g_out), NSPP_OK);
        nspp_vec before[NSPP_MAX_ROBOTS];
        for (int i = 0; i < n; i++)
            before[i] = nspp_fleet_robot(f, i)->pos;
        nspp_fleet_integrate(f, g_out, TICK);
        for (int i = 0; i < n; i++) {
            const nspp_robot *a = nspp_fleet_robot(f, i);
            res.len[i] += hypotf(a->pos.x - before[i].x, a->pos.y - before[i].y);
            res.min_obs_gap = fminf(res.min_obs_gap, boundary_gap(f->def.map, a->pos, a->def.radius_px));
            for (int j = i + 1; j < n; j++) {
                const nspp_robot *b = nspp_fleet_robot(f, j);
                res.min_gap = fminf(res.min_gap, hypotf(a->pos.x - b->pos.x, a->pos.y - b->pos.y) -
                                                     a->def.radius_px - b->def.radius_px);
            }
            for (int k = 0; k < nspp_fleet_mover_count(f); k++) {
                const nspp_disk d = nspp_fleet_mover(f, k);
                res.min_gap = fminf(res.min_gap, hypotf(a->pos.x - d.c.x, a->pos.y - d.c.y) - a->def.radius_px - d.r);
            }
        }
        if (trail && *trail_n < trail_max)
            trail[(*trail_n)++] = nspp_fleet_robot(f, trail_robot)->pos;
        res.steps = s + 1;
    }
    if (nspp_fleet_done(f))
        res.done = true;
    for (int i = 0; i < n; i++) {
        res.yields += nspp_fleet_robot(f, i)->yields;
        res.sector_waits += nspp_fleet_robot(f, i)->sector_waits;
        res.route_waits += nspp_fleet_robot(f, i)->route_waits;
    }
    return res;
}

/* ------------------------------------------------------------------ API */

static void test_fleet_defaults(void **state)
{
    (void)state;
    const nspp_fleet_def d = nspp_fleet_def_default();
    assert_null(d.map);
    assert_int_equal(d.n_robots, 0);
    assert_false(d.paper_strict);
    assert_true(d.resolve_chains);
    assert_float_equal(d.avoid.sector_h, 4.5f, 0.0f);
    assert_float_equal(d.avoid.sector_deg, 45.0f, 0.0f);
    assert_float_equal(d.control.alpha_switch_rad, 0.03f, 0.0f);
    assert_true(d.arrive_tol_px > 0.0f && d.arrive_tol_px <= 4.0f);
    assert_string_equal(nspp_robot_state_str(NSPP_ROBOT_WAIT_SECTOR), "wait-sector");
    assert_string_equal(nspp_robot_state_str(NSPP_ROBOT_ARRIVED), "arrived");
}

static void test_fleet_init_rejects_bad_input(void **state)
{
    (void)state;
    nspp_fleet_def d = nspp_fleet_def_default();
    nspp_robot_def rs[NSPP_MAX_ROBOTS + 1];
    for (int i = 0; i <= NSPP_MAX_ROBOTS; i++)
        rs[i] = R(i + 1, 60.0f + 25.0f * (float)(i % 30), 60.0f + 100.0f * (float)(i / 30), 800, 800);
    d.map = &k_fig9;
    d.robots = rs;
    d.n_robots = 2;
    rs[0] = R(1, 100, 100, 800, 800);
    rs[1] = R(2, 800, 100, 100, 800);
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
    d.map = NULL;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_ERR_INVALID);
    d.map = &k_fig9;
    rs[1].priority = 1; /* duplicate */
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_ERR_INVALID);
    rs[1].priority = 0;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_ERR_INVALID);
    rs[1].priority = 2;
    rs[1].start = V(10, 400); /* closer than its radius to the boundary */
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_ERR_INVALID);
    rs[1].start = V(450, 430); /* inside obstacle 4 */
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_ERR_INVALID);
    rs[1].start = V(800, 100);
    rs[1].speed_px_s = 0.0f;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_ERR_INVALID);
    rs[1].speed_px_s = 100.0f;
    rs[1].round_trips = -1;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_ERR_INVALID);
    rs[1].round_trips = 0;
    rs[1].radius_px = NAN;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_ERR_INVALID);
    rs[1].radius_px = 20.0f;
    d.avoid.sector_h = 3.5f;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_ERR_INVALID);
    d.avoid.sector_h = 4.5f;
    d.avoid.sector_deg = 25.0f;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_ERR_INVALID);
    d.avoid.sector_deg = 45.0f;
    /* Capacity: robots, movers, mover points. Every robot has its own agent and planner,
     * so distinct radii are not limited (three here). */
    d.map = &k_empty;
    d.n_robots = NSPP_MAX_ROBOTS + 1;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_ERR_CAPACITY);
    d.n_robots = 3;
    for (int i = 0; i < d.n_robots; i++)
        rs[i].radius_px = 10.0f + (float)i;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
    d.n_robots = 2;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
    nspp_point pts[NSPP_MAX_MOVER_POINTS + 1];
    for (int k = 0; k <= NSPP_MAX_MOVER_POINTS; k++) {
        pts[k].x = 300 + k;
        pts[k].y = 500;
    }
    nspp_mover_def m[NSPP_MAX_MOVERS + 1];
    for (int k = 0; k <= NSPP_MAX_MOVERS; k++) {
        m[k].radius_px = 10.0f;
        m[k].path = pts;
        m[k].n = 2;
        m[k].speed_px_s = 10.0f;
    }
    d.movers = m;
    d.n_movers = NSPP_MAX_MOVERS;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
    d.n_movers = NSPP_MAX_MOVERS + 1;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_ERR_CAPACITY);
    d.n_movers = 1;
    m[0].n = NSPP_MAX_MOVER_POINTS + 1;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_ERR_CAPACITY);
    m[0].n = 0;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_ERR_INVALID);
    m[0].n = 2;
    m[0].speed_px_s = -1.0f;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_ERR_INVALID);
    m[0].speed_px_s = 1.0f;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
    /* Step and pose checks. */
    assert_int_equal(nspp_fleet_step(&g_fleet, 0.0f, g_out), NSPP_ERR_INVALID);
    assert_int_equal(nspp_fleet_step(&g_fleet, NAN, g_out), NSPP_ERR_INVALID);
    assert_int_equal(nspp_fleet_set_pose(&g_fleet, 5, V(1, 1), 0.0f), NSPP_ERR_INVALID);
    assert_int_equal(nspp_fleet_set_pose(&g_fleet, 0, V(NAN, 1), 0.0f), NSPP_ERR_INVALID);
    assert_int_equal(nspp_fleet_set_pose(&g_fleet, 0, V(300, 300), 7.0f), NSPP_OK);
    assert_true(nspp_fleet_robot(&g_fleet, 0)->heading_rad <= NSPP_PI);
    assert_null(nspp_fleet_robot(&g_fleet, 2));
}

static void test_fleet_sorts_by_priority_and_builds_views(void **state)
{
    (void)state;
    nspp_fleet_def d = nspp_fleet_def_default();
    const nspp_robot_def rs[3] = {R(7, 100, 700, 700, 700), R(2, 100, 100, 700, 100), R(4, 100, 400, 700, 400)};
    const nspp_point mp[2] = {{440, 200}, {440, 600}};
    const nspp_mover_def m = {15.0f, mp, 2, 50.0f};
    d.map = &k_empty;
    d.robots = rs;
    d.n_robots = 3;
    d.movers = &m;
    d.n_movers = 1;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
    assert_int_equal(nspp_fleet_count(&g_fleet), 3);
    assert_int_equal(nspp_fleet_robot(&g_fleet, 0)->def.priority, 2);
    assert_int_equal(nspp_fleet_robot(&g_fleet, 1)->def.priority, 4);
    assert_int_equal(nspp_fleet_robot(&g_fleet, 2)->def.priority, 7);
    nspp_disk disks[8];
    /* Robot 0 sees the mover only; robot 2 the mover and both higher robots. */
    assert_int_equal(nspp_fleet_view(&g_fleet, 0, disks, 8), 1);
    /* The mover as planned around: its sweep over the next 0.5 s (centre 0.25 s ahead,
     * radius grown by 0.25 s of travel); nspp_fleet_mover gives its body. */
    assert_float_equal(disks[0].r, 15.0f + 0.25f * 50.0f, 1e-4f);
    assert_float_equal(disks[0].c.y, 200.0f + 0.25f * 50.0f, 1e-3f);
    assert_float_equal(nspp_fleet_mover(&g_fleet, 0).r, 15.0f, 0.0f);
    assert_float_equal(nspp_fleet_mover(&g_fleet, 0).c.y, 200.0f, 0.0f);
    d.mover_lookahead_s = 0.0f;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
    assert_int_equal(nspp_fleet_view(&g_fleet, 0, disks, 8), 1);
    assert_float_equal(disks[0].r, 15.0f, 0.0f);
    assert_int_equal(nspp_fleet_view(&g_fleet, 2, disks, 8), 3);
    assert_float_equal(disks[1].c.y, 100.0f, 1e-3f);
    assert_float_equal(disks[2].c.y, 400.0f, 1e-3f);
    assert_int_equal(nspp_fleet_view(&g_fleet, 2, disks, 1), 3); /* count, even when truncated */
    assert_int_equal(nspp_fleet_view(&g_fleet, 3, disks, 8), 0);
}

static void test_fleet_mover_walks_back_and_forth(void **state)
{
    (void)state;
    nspp_fleet_def d = nspp_fleet_def_default();
    const nspp_point mp[3] = {{100, 440}, {400, 440}, {400, 540}};
    const nspp_mover_def m = {20.0f, mp, 3, 100.0f};
    d.map = &k_empty;
    d.movers = &m;
    d.n_movers = 1;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
    assert_int_equal(nspp_fleet_mover_count(&g_fleet), 1);
    float maxy = 0.0f, minx = 1e9f;
    int back = 0;
    for (int s = 0; s < 300; s++) { /* 11.4 s: 1140 px along a 400 px polyline */
        const nspp_disk before = nspp_fleet_mover(&g_fleet, 0);
        assert_int_equal(nspp_fleet_step(&g_fleet, TICK, g_out), NSPP_OK);
        const nspp_disk now = nspp_fleet_mover(&g_fleet, 0);
        const float moved = hypotf(now.c.x - before.c.x, now.c.y - before.c.y);
        assert_true(moved <= 100.0f * TICK + 1e-3f);
        assert_true(now.c.x >= 100.0f - 1e-3f && now.c.x <= 400.0f + 1e-3f);
        assert_true(now.c.y >= 440.0f - 1e-3f && now.c.y <= 540.0f + 1e-3f);
        maxy = fmaxf(maxy, now.c.y);
        minx = fminf(minx, now.c.x);
        if (now.c.y < before.c.y - 1e-3f)
            back = 1;
    }
    assert_float_equal(maxy, 540.0f, 4.0f); /* reached the far end */
    assert_float_equal(minx, 100.0f, 4.0f); /* and came back to the start */
    assert_true(back);
}

static void test_fleet_single_robot_round_trips(void **state)
{
    (void)state;
    nspp_fleet_def d = nspp_fleet_def_default();
    nspp_robot_def r = R(1, 100, 100, 700, 300);
    r.heading_rad = 2.0f;
    r.round_trips = 2;
    d.map = &k_empty;
    d.robots = &r;
    d.n_robots = 1;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
    assert_int_equal(nspp_fleet_robot(&g_fleet, 0)->legs_total, 4);
    const run_result res = run(&g_fleet, 2000, 0, NULL, 0, NULL);
    assert_true(res.done);
    const nspp_robot *a = nspp_fleet_robot(&g_fleet, 0);
    assert_int_equal(a->legs_done, 4);
    assert_int_equal(a->state, NSPP_ROBOT_ARRIVED);
    /* Back at the start after two round trips, within the arrival tolerance. */
    assert_true(hypotf(a->pos.x - 100.0f, a->pos.y - 100.0f) <= d.arrive_tol_px);
    const float leg = hypotf(600.0f, 200.0f);
    assert_true(res.len[0] < 4.0f * leg + 8.0f);
    assert_true(res.len[0] > 4.0f * leg - 8.0f);
    /* Arrived robots stay put and get zero wheels. */
    assert_int_equal(nspp_fleet_step(&g_fleet, TICK, g_out), NSPP_OK);
    assert_float_equal(g_out[0].vl, 0.0f, 0.0f);
    assert_float_equal(g_out[0].vr, 0.0f, 0.0f);
}

static void test_fleet_lower_robot_in_sector_stops_higher(void **state)
{
    (void)state;
    nspp_fleet_def d = nspp_fleet_def_default();
    d.avoid.priority_mode = NSPP_PRIORITY_PATH; /* the paper's rule: the higher robot stops */
    /* Robot 1 drives +x; robot 2 sits 70 px ahead of it, heading away, its goal behind it. */
    nspp_robot_def rs[2] = {R(1, 100, 400, 700, 400), R(2, 170, 400, 170, 700)};
    rs[1].heading_rad = 0.0f; /* rotating first: not moving yet */
    d.map = &k_empty;
    d.robots = rs;
    d.n_robots = 2;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
    assert_int_equal(nspp_fleet_step(&g_fleet, TICK, g_out), NSPP_OK);
    const nspp_robot *a = nspp_fleet_robot(&g_fleet, 0);
    const nspp_robot *b = nspp_fleet_robot(&g_fleet, 1);
    assert_int_equal(a->state, NSPP_ROBOT_WAIT_SECTOR);
    assert_int_equal(a->wait_on, 1);
    assert_int_equal(a->sector_waits, 1);
    assert_float_equal(g_out[0].vl, 0.0f, 0.0f);
    assert_float_equal(g_out[0].vr, 0.0f, 0.0f);
    /* Robot 2 is never stopped by the higher robot (robot 1 is behind it anyway). */
    assert_true(b->state == NSPP_ROBOT_ROTATING || b->state == NSPP_ROBOT_DRIVING);
    /* Once robot 2 has left, robot 1 goes on and both arrive. */
    const run_result res = run(&g_fleet, 2000, 0, NULL, 0, NULL);
    assert_true(res.done);
    assert_true(res.min_gap >= 0.0f);
}

static void test_fleet_no_route_waits_in_place(void **state)
{
    (void)state;
    nspp_fleet_def d = nspp_fleet_def_default();
    d.park_aside = false; /* a parked robot that never moves (the paper): docs/agent.md#parked-robots */
    /* Robot 1 is parked on robot 2's goal (already there: arrives at once). */
    nspp_robot_def rs[2] = {R(1, 600, 400, 600, 400), R(2, 200, 400, 600, 400)};
    rs[0].goal = V(600.5f, 400.0f);
    rs[1].goal = V(600, 410);
    rs[1].heading_rad = 1.0f;
    d.map = &k_empty;
    d.robots = rs;
    d.n_robots = 2;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
    for (int s = 0; s < 200; s++) {
        assert_int_equal(nspp_fleet_step(&g_fleet, TICK, g_out), NSPP_OK);
        nspp_fleet_integrate(&g_fleet, g_out, TICK);
        const nspp_robot *b = nspp_fleet_robot(&g_fleet, 1);
        assert_int_equal(nspp_fleet_robot(&g_fleet, 0)->state, NSPP_ROBOT_ARRIVED);
        assert_int_equal(b->state, NSPP_ROBOT_WAIT_ROUTE);
        assert_int_equal(b->path.n, 0);
        assert_float_equal(g_out[1].vl, 0.0f, 0.0f);
        assert_float_equal(g_out[1].vr, 0.0f, 0.0f);
        assert_float_equal(b->pos.x, 200.0f, 0.0f);
        assert_float_equal(b->pos.y, 400.0f, 0.0f);
        assert_float_equal(b->heading_rad, 1.0f, 1e-6f);
        assert_int_equal(b->wait_on, 0);
    }
    assert_int_equal(nspp_fleet_robot(&g_fleet, 1)->route_waits, 1);
    assert_float_equal(nspp_fleet_robot(&g_fleet, 1)->route_wait_s, 200.0f * TICK, 1e-3f);
    assert_float_equal(nspp_fleet_robot(&g_fleet, 1)->wait_time_s, 200.0f * TICK, 1e-3f);
    assert_false(nspp_fleet_done(&g_fleet));
}


/* ------------------------------------------------------------------ waiting chains */

/* Robot 2 parks (arrives at once) in the middle of robot 1's straight route: robot 1's
 * sector holds it forever unless the stall is resolved; with resolution it yields,
 * plans around robot 2 and arrives. */
static void test_fleet_stall_on_parked_lower_robot_is_resolved(void **state)
{
    (void)state;
    nspp_fleet_def d = nspp_fleet_def_default();
    d.park_aside = false; /* a parked robot that never moves (the paper): docs/agent.md#parked-robots */
    nspp_robot_def rs[2] = {R(1, 100, 440, 780, 440), R(2, 440, 440, 440, 440)};
    d.map = &k_empty;
    d.robots = rs;
    d.n_robots = 2;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
    run_result res = run(&g_fleet, 1500, 0, NULL, 0, NULL);
    assert_true(res.done);
    assert_true(res.min_gap >= 0.0f);
    const nspp_robot *a = nspp_fleet_robot(&g_fleet, 0);
    assert_true(a->yields >= 1);
    assert_true(a->sector_waits >= 1);
    /* The parked robot never moved. */
    assert_float_equal(nspp_fleet_robot(&g_fleet, 1)->pos.x, 440.0f, 0.0f);

    /* Without resolution robot 1 waits in its sector for good. */
    d.resolve_chains = false;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
    res = run(&g_fleet, 1500, 0, NULL, 0, NULL);
    assert_false(res.done);
    assert_int_equal(nspp_fleet_robot(&g_fleet, 0)->state, NSPP_ROBOT_WAIT_SECTOR);
    assert_int_equal(nspp_fleet_robot(&g_fleet, 0)->yields, 0);
    assert_true(res.min_gap >= 0.0f);
}


/* A two-robot wait-for cycle: robot 2 sits in robot 1's sector (robot 1 waits on it) and
 * its goal lies inside robot 1's dilated disk (robot 2 has no route: it waits on robot 1).
 * The cycle rule makes robot 1 yield within cycle_s, long before the stall timer. */
static void test_fleet_wait_cycle_is_detected_and_broken(void **state)
{
    (void)state;
    nspp_fleet_def d = nspp_fleet_def_default();
    d.avoid.priority_mode = NSPP_PRIORITY_PATH; /* the cycle needs the higher robot to wait */
    nspp_robot_def rs[2] = {R(1, 300, 440, 780, 440), R(2, 380, 440, 270, 440)};
    rs[1].heading_rad = 0.0f;
    d.map = &k_empty;
    d.robots = rs;
    d.n_robots = 2;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
    assert_int_equal(nspp_fleet_step(&g_fleet, TICK, g_out), NSPP_OK);
    assert_int_equal(nspp_fleet_robot(&g_fleet, 0)->state, NSPP_ROBOT_WAIT_SECTOR);
    assert_int_equal(nspp_fleet_robot(&g_fleet, 0)->wait_on, 1);
    assert_int_equal(nspp_fleet_robot(&g_fleet, 1)->state, NSPP_ROBOT_WAIT_ROUTE);
    assert_int_equal(nspp_fleet_robot(&g_fleet, 1)->wait_on, 0);
    int first_yield = -1;
    float min_gap = 1e9f;
    for (int s = 1; s < 1500 && !nspp_fleet_done(&g_fleet); s++) {
        nspp_fleet_integrate(&g_fleet, g_out, TICK);
        const nspp_robot *a = nspp_fleet_robot(&g_fleet, 0), *b = nspp_fleet_robot(&g_fleet, 1);
        min_gap = fminf(min_gap, hypotf(a->pos.x - b->pos.x, a->pos.y - b->pos.y) - 40.0f);
        assert_int_equal(nspp_fleet_step(&g_fleet, TICK, g_out), NSPP_OK);
        if (first_yield < 0 && a->yields > 0)
            first_yield = s;
    }
    assert_true(nspp_fleet_done(&g_fleet));
    assert_true(min_gap >= 0.0f);
    assert_true(first_yield > 0);
    assert_true((float)first_yield * TICK < d.stall_s); /* the cycle rule, not the stall timer */
    assert_int_equal(nspp_fleet_robot(&g_fleet, 1)->yields, 0);

    /* Unresolved, both wait for good, in place. */
    d.resolve_chains = false;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
    for (int s = 0; s < 500; s++) {
        assert_int_equal(nspp_fleet_step(&g_fleet, TICK, g_out), NSPP_OK);
        nspp_fleet_integrate(&g_fleet, g_out, TICK);
    }
    assert_int_equal(nspp_fleet_robot(&g_fleet, 0)->state, NSPP_ROBOT_WAIT_SECTOR);
    assert_int_equal(nspp_fleet_robot(&g_fleet, 1)->state, NSPP_ROBOT_WAIT_ROUTE);
    assert_float_equal(nspp_fleet_robot(&g_fleet, 0)->pos.x, 300.0f, 0.0f);
    assert_float_equal(nspp_fleet_robot(&g_fleet, 1)->pos.x, 380.0f, 0.0f);
}


/* Dead-end aisle (one robot wide, closed at x = 640): robot 2 is inside and wants out,
 * robot 1 drives in towards the end. Robot 2 has no route while robot 1 blocks the mouth
 * and robot 1 waits on its sector: a cycle with no detour, so robot 1 backs off out of
 * the aisle until robot 2 has left, then drives in. */
static const nspp_point k_a1[] = {{300, 300}, {640, 300}, {640, 412}, {300, 412}};
static const nspp_point k_a2[] = {{300, 468}, {640, 468}, {640, 580}, {300, 580}};
static const nspp_point k_a3[] = {{640, 300}, {700, 300}, {700, 580}, {640, 580}};
static const nspp_polygon k_aisle_obs[3] = {{k_a1, 4}, {k_a2, 4}, {k_a3, 4}};
static const nspp_map k_aisle = {{0, 0, 880, 880}, NSPP_WORLD_RECT, k_aisle_obs, 3};

static void test_fleet_dead_end_aisle_backs_off(void **state)
{
    (void)state;
    nspp_fleet_def d = nspp_fleet_def_default();
    nspp_robot_def rs[2] = {R(1, 150, 440, 600, 440), R(2, 560, 440, 150, 600)};
    d.map = &k_aisle;
    d.robots = rs;
    d.n_robots = 2;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
    bool backed = false;
    float min_gap = 1e9f, min_obs = 1e9f;
    for (int s = 0; s < 2000 && !nspp_fleet_done(&g_fleet); s++) {
        assert_int_equal(nspp_fleet_step(&g_fleet, TICK, g_out), NSPP_OK);
        if (g_out[0].vl < 0.0f && g_out[0].vr < 0.0f) {
            backed = true;
            assert_int_equal(nspp_fleet_robot(&g_fleet, 0)->state, NSPP_ROBOT_YIELDING);
        }
        nspp_fleet_integrate(&g_fleet, g_out, TICK);
        const nspp_robot *a = nspp_fleet_robot(&g_fleet, 0), *b = nspp_fleet_robot(&g_fleet, 1);
        min_gap = fminf(min_gap, hypotf(a->pos.x - b->pos.x, a->pos.y - b->pos.y) - 40.0f);
        min_obs = fminf(min_obs, fminf(boundary_gap(&k_aisle, a->pos, 20.0f), boundary_gap(&k_aisle, b->pos, 20.0f)));
    }
    printf("  aisle: done %d, robot 1 yields %d, min gap %.2f px, min obstacle gap %.2f px\n",
           nspp_fleet_done(&g_fleet), nspp_fleet_robot(&g_fleet, 0)->yields, (double)min_gap, (double)min_obs);
    assert_true(nspp_fleet_done(&g_fleet));
    assert_true(backed);
    assert_true(nspp_fleet_robot(&g_fleet, 0)->yields >= 1 && nspp_fleet_robot(&g_fleet, 0)->yields <= 3);
    assert_true(min_gap >= 0.0f);
    assert_true(min_obs >= 0.0f);

    /* Without resolution: stuck, both waiting. */
    d.resolve_chains = false;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
    const run_result r = run(&g_fleet, 1000, 0, NULL, 0, NULL);
    assert_false(r.done);
    assert_int_equal(nspp_fleet_robot(&g_fleet, 1)->state, NSPP_ROBOT_WAIT_ROUTE);
}

/* A robot crossing a moving obstacle's beat keeps clear of it. */
static void test_fleet_moving_obstacle_is_avoided(void **state)
{
    (void)state;
    nspp_fleet_def d = nspp_fleet_def_default();
    const nspp_point mp[2] = {{440, 150}, {440, 730}};
    const nspp_mover_def m = {25.0f, mp, 2, 60.0f};
    nspp_robot_def rs[2] = {R(1, 100, 440, 780, 440), R(2, 100, 300, 780, 600)};
    rs[0].round_trips = 2;
    rs[1].round_trips = 2;
    d.map = &k_empty;
    d.robots = rs;
    d.n_robots = 2;
    d.movers = &m;
    d.n_movers = 1;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
    const run_result res = run(&g_fleet, 6000, 0, NULL, 0, NULL);
    printf("  mover: done %d in %d steps, min gap %.2f px, waits %d/%d, yields %d\n", res.done, res.steps,
           (double)res.min_gap, res.sector_waits, res.route_waits, res.yields);
    assert_true(res.done);
    assert_true(res.min_gap >= 0.0f);
}


/* ------------------------------------------------------------------ fig9-like round trips */

/* Paper §4.1: 25 round trips (about 6 s optimised). Under ASan (about 0.6 s per trip)
 * 8 trips keep the suite within budget; the bench runs the full count. */
#ifndef FIG9_TRIPS
#if defined(__SANITIZE_ADDRESS__)
#define FIG9_TRIPS 8
#else
#define FIG9_TRIPS 25
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define MEASURE_STRICT 0 /* printed measurements only: skipped under ASan to save time */
#else
#define MEASURE_STRICT 1
#endif
#define TRAIL_MAX 1500

typedef struct trail {
    int n;
    nspp_vec p[TRAIL_MAX];
} trail;

static trail g_trails[3][2]; /* [robot][direction]: reference trails */

static float trail_dist(const trail *t, nspp_vec q)
{
    float best = 1e9f;
    for (int k = 1; k < t->n; k++)
        best = fminf(best, nspp_geom_dist_point_segment(q, t->p[k - 1], t->p[k]));
    return t->n == 1 ? hypotf(q.x - t->p[0].x, q.y - t->p[0].y) : best;
}

static void fig9_robots(nspp_robot_def *rs, int trips)
{
    rs[0] = R(1, 80, 80, 800, 800);
    rs[1] = R(2, 820, 60, 60, 340);
    rs[2] = R(3, 820, 560, 60, 820);
    for (int i = 0; i < 3; i++)
        rs[i].round_trips = trips;
}

/* Run robot `who` of the fig9 set alone for one round trip and keep its two trails. */
static void fig9_solo(int who, trail out[2])
{
    nspp_fleet_def d = nspp_fleet_def_default();
    nspp_robot_def rs[3];
    fig9_robots(rs, 1);
    d.map = &k_fig9;
    d.robots = &rs[who];
    d.n_robots = 1;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
    out[0].n = out[1].n = 0;
    for (int s = 0; s < 4000 && !nspp_fleet_done(&g_fleet); s++) {
        assert_int_equal(nspp_fleet_step(&g_fleet, TICK, g_out), NSPP_OK);
        nspp_fleet_integrate(&g_fleet, g_out, TICK);
        const nspp_robot *a = nspp_fleet_robot(&g_fleet, 0);
        trail *t = &out[a->legs_done % 2];
        if (a->legs_done < 2 && t->n < TRAIL_MAX)
            t->p[t->n++] = a->pos;
    }
    assert_true(nspp_fleet_done(&g_fleet));
}

static void test_fleet_fig9_round_trips(void **state)
{
    (void)state;
    for (int i = 0; i < 3; i++)
        fig9_solo(i, g_trails[i]);

    nspp_fleet_def d = nspp_fleet_def_default();
    nspp_robot_def rs[3];
    fig9_robots(rs, FIG9_TRIPS);
    d.map = &k_fig9;
    d.robots = rs;
    d.n_robots = 3;
    assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
    float dev[3] = {0, 0, 0};      /* max distance from the solo trail (robots 2, 3) */
    float dev1_later = 0.0f;       /* robot 1 on trips 2.. vs its own first trip */
    trail *first = NULL;           /* robot 1's first trip in the fleet, per direction */
    static trail r1_first[2];
    r1_first[0].n = r1_first[1].n = 0;
    float min_gap = 1e9f, min_obs = 1e9f;
    int steps = 0;
    const int max_steps = FIG9_TRIPS * 2 * 600;
    for (; steps < max_steps && !nspp_fleet_done(&g_fleet); steps++) {
        assert_int_equal(nspp_fleet_step(&g_fleet, TICK, g_out), NSPP_OK);
        nspp_fleet_integrate(&g_fleet, g_out, TICK);
        for (int i = 0; i < 3; i++) {
            const nspp_robot *a = nspp_fleet_robot(&g_fleet, i);
            min_obs = fminf(min_obs, boundary_gap(&k_fig9, a->pos, a->def.radius_px));
            for (int j = i + 1; j < 3; j++) {
                const nspp_robot *b = nspp_fleet_robot(&g_fleet, j);
                min_gap = fminf(min_gap, hypotf(a->pos.x - b->pos.x, a->pos.y - b->pos.y) - 40.0f);
            }
            if (a->state == NSPP_ROBOT_ARRIVED)
                continue;
            const int dir = a->legs_done % 2;
            if (i == 0) {
                first = &r1_first[dir];
                if (a->legs_done < 2) {
                    if (first->n < TRAIL_MAX)
                        first->p[first->n++] = a->pos;
                } else {
                    const float dv = trail_dist(first, a->pos);
                    if (dv > 4.0f && getenv("FLEET_DEBUG"))
                        printf("    r1 leg %d step %d pos %.1f,%.1f dev %.2f state %s\n", a->legs_done, steps,
                               (double)a->pos.x, (double)a->pos.y, (double)dv, nspp_robot_state_str(a->state));
                    dev1_later = fmaxf(dev1_later, dv);
                }
            } else {
                dev[i] = fmaxf(dev[i], trail_dist(&g_trails[i][dir], a->pos));
            }
        }
    }
    int yields = 0, sw = 0, rw = 0;
    for (int i = 0; i < 3; i++) {
        const nspp_robot *a = nspp_fleet_robot(&g_fleet, i);
        yields += a->yields;
        sw += a->sector_waits;
        rw += a->route_waits;
    }
    printf("  fig9 x%d round trips: done %d in %d steps (%.0f s), min gap %.2f px, min obstacle gap %.2f px, "
           "robot 1 later-trip deviation %.2f px, detours r2 %.1f r3 %.1f px, waits %d/%d, yields %d\n",
           FIG9_TRIPS, nspp_fleet_done(&g_fleet), steps, (double)((float)steps * TICK), (double)min_gap,
           (double)min_obs, (double)dev1_later, (double)dev[1], (double)dev[2], sw, rw, yields);
    assert_true(nspp_fleet_done(&g_fleet));
    for (int i = 0; i < 3; i++)
        assert_int_equal(nspp_fleet_robot(&g_fleet, i)->legs_done, 2 * FIG9_TRIPS);
    assert_true(min_gap >= 0.0f);
    assert_true(min_obs >= 0.0f);
    /* Paper §4.1: robot 1's trajectory barely changes across round trips ... */
    assert_true(dev1_later <= 10.0f);
    /* ... while the lower robots detour around it at some point. */
    assert_true(dev[1] > 10.0f || dev[2] > 10.0f);

    /* The literal rules on the same map, one round trip (printed, not asserted). */
    if (MEASURE_STRICT) {
        fig9_robots(rs, 1);
        d.paper_strict = true;
        d.planner.paper_strict = true;
        assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
        const run_result r = run(&g_fleet, 2 * STRICT_STEPS, 0, NULL, 0, NULL);
        printf("  fig9 paper_strict (fleet and planner), 1 round trip, %d steps: legs done %d/%d/%d of 2, "
               "min gap %.2f px, min obstacle gap %.2f px\n",
               2 * STRICT_STEPS, nspp_fleet_robot(&g_fleet, 0)->legs_done, nspp_fleet_robot(&g_fleet, 1)->legs_done,
               nspp_fleet_robot(&g_fleet, 2)->legs_done, (double)r.min_gap, (double)r.min_obs_gap);
    }
}

/* ------------------------------------------------------------------ circle benchmark */

/* Paper §4.2: P1..P8 on a circle of radius 260 around (440, 440); robot at Pk goes to
 * P(k+4). order[k] = priority of the robot at P(k+1) (8 positions) or P(2k+1) (4). */
static void circle_setup(nspp_fleet_def *d, nspp_robot_def *rs, const int *order, int n, bool strict)
{
    *d = nspp_fleet_def_default();
    d->paper_strict = strict;
    for (int k = 0; k < n; k++) {
        const float a = 2.0f * NSPP_PI * (float)k / (float)n;
        const float sx = 440.0f + 260.0f * cosf(a), sy = 440.0f + 260.0f * sinf(a);
        const float gx = 440.0f - 260.0f * cosf(a), gy = 440.0f - 260.0f * sinf(a);
        rs[k] = R(order[k], sx, sy, gx, gy);
    }
    d->map = &k_circle;
    d->robots = rs;
    d->n_robots = n;
}

static void circle_runs(const int (*orders)[8], int n_orders, int n, const char *label)
{
    int strict_done = 0, strict_overlap = 0, strict_arrived = 0;
    float strict_min_gap = 1e9f;
    for (int c = 0; c < n_orders; c++) {
        nspp_fleet_def d;
        nspp_robot_def rs[8];
        circle_setup(&d, rs, orders[c], n, false);
        assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
        const run_result res = run(&g_fleet, 3000, 0, NULL, 0, NULL);
        float atl = 0.0f, mtl = 0.0f;
        for (int i = 0; i < n; i++) {
            atl += res.len[i] / (float)n;
            mtl = fmaxf(mtl, res.len[i]);
        }
        char name[16];
        for (int k = 0; k < n; k++)
            name[k] = (char)('0' + orders[c][k]);
        name[n] = 0;
        printf("  %s NSPP(%s): done %d in %d steps, ATL %.0f MTL %.0f, min gap %.2f px, waits %d/%d, yields %d\n",
               label, name, res.done, res.steps, (double)atl, (double)mtl, (double)res.min_gap, res.sector_waits,
               res.route_waits, res.yields);
        assert_true(res.done);
        assert_true(res.min_gap >= 0.0f);
        assert_true(res.min_obs_gap >= 0.0f);

        if (!MEASURE_STRICT && n > 4)
            continue;
        circle_setup(&d, rs, orders[c], n, true);
        assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
        const run_result sr = run(&g_fleet, STRICT_STEPS, 0, NULL, 0, NULL);
        strict_done += sr.done;
        strict_overlap += sr.min_gap < 0.0f;
        strict_min_gap = fminf(strict_min_gap, sr.min_gap);
        for (int i = 0; i < n; i++)
            strict_arrived += nspp_fleet_robot(&g_fleet, i)->state == NSPP_ROBOT_ARRIVED;
    }
    if (!MEASURE_STRICT && n > 4) {
        printf("  %s paper_strict: skipped under ASan\n", label);
        return;
    }
    printf("  %s paper_strict: %d of %d runs finished within %d steps, %d of %d robots arrived, "
           "%d runs with an overlap (min gap %.1f px)\n",
           label, strict_done, n_orders, STRICT_STEPS, strict_arrived, n * n_orders, strict_overlap, (double)strict_min_gap);
}

static void test_fleet_circle4_all_configurations(void **state)
{
    (void)state;
    /* Robot 1 at P1; robots 2, 3, 4 in every order on P3, P5, P7. */
    static const int orders[6][8] = {{1, 2, 3, 4}, {1, 2, 4, 3}, {1, 3, 2, 4},
                                     {1, 3, 4, 2}, {1, 4, 2, 3}, {1, 4, 3, 2}};
    circle_runs(orders, 6, 4, "circle4");
}


/* Which fix matters: each paper rule restored alone on the six circle4 runs (printed,
 * not asserted; docs/paper.md quotes them). */
static void test_fleet_circle4_strict_ablation(void **state)
{
    (void)state;
    if (!MEASURE_STRICT) {
        printf("  (ablation skipped under ASan)\n");
        return;
    }
    static const int orders[6][8] = {{1, 2, 3, 4}, {1, 2, 4, 3}, {1, 3, 2, 4},
                                     {1, 3, 4, 2}, {1, 4, 2, 3}, {1, 4, 3, 2}};
    static const char *const names[5] = {"all fixes", "control strict", "sector only (no corridor)",
                                         "no chain resolution", "paper_strict"};
    for (int v = 0; v < 5; v++) {
        int done = 0, arrived = 0, overlap = 0, yields = 0;
        float worst = 1e9f;
        for (int c = 0; c < 6; c++) {
            nspp_fleet_def d;
            nspp_robot_def rs[8];
            circle_setup(&d, rs, orders[c], 4, v == 4);
            d.control.paper_strict = v == 1;
            d.avoid.paper_strict = v == 2;
            d.resolve_chains = v != 3;
            assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
            const run_result r = run(&g_fleet, STRICT_STEPS, 0, NULL, 0, NULL);
            done += r.done;
            overlap += r.min_gap < 0.0f;
            worst = fminf(worst, r.min_gap);
            yields += r.yields;
            for (int i = 0; i < 4; i++)
                arrived += nspp_fleet_robot(&g_fleet, i)->state == NSPP_ROBOT_ARRIVED;
        }
        printf("  circle4 %-26s runs done %d/6, robots arrived %2d/24, runs with overlap %d (min gap %.1f px), yields %d\n",
               names[v], done, arrived, overlap, (double)worst, yields);
    }
}

/* Robot 1 at P1, the other seven shuffled by a fixed-seed LCG (seed advanced). */
static void seeded_order(int order[8], uint32_t *seed)
{
    for (int k = 0; k < 8; k++)
        order[k] = k + 1;
    for (int k = 7; k > 1; k--) {
        *seed = *seed * 1664525u + 1013904223u;
        const int j = 1 + (int)((*seed >> 8) % (uint32_t)k);
        const int t = order[k];
        order[k] = order[j];
        order[j] = t;
    }
}

static void test_fleet_circle8_seeded_sample(void **state)
{
    (void)state;
    /* Robot 1 at P1, the other seven shuffled with a fixed-seed LCG, plus the paper's
     * best and worst eight-robot configurations (Fig. 15). */
    enum { N_CFG = 6 };
    int orders[N_CFG][8] = {{1, 4, 6, 3, 2, 8, 7, 5}, {1, 8, 5, 2, 6, 7, 4, 3}};
    uint32_t seed = 12345u;
    for (int c = 2; c < N_CFG; c++)
        seeded_order(orders[c], &seed);
    circle_runs((const int (*)[8])orders, N_CFG, 8, "circle8");
}

/* Both priority modes on the kinematic integrator over a seeded sample of circle-8 orders
 * (docs/paper.md#moving-priority): no overlap, every robot arrives, and each robot's time
 * in state adds up to the time it took. */
static void test_fleet_circle8_both_priority_modes(void **state)
{
    (void)state;
    enum { N_CFG = 5 };
    int orders[N_CFG][8];
    uint32_t seed = 2021u;
    for (int c = 0; c < N_CFG; c++)
        seeded_order(orders[c], &seed);
    for (int mode = 0; mode < 2; mode++) {
        int steps = 0;
        for (int c = 0; c < N_CFG; c++) {
            nspp_fleet_def d;
            nspp_robot_def rs[8];
            circle_setup(&d, rs, orders[c], 8, false);
            d.avoid.priority_mode = mode ? NSPP_PRIORITY_MOVING : NSPP_PRIORITY_PATH;
            assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
            const run_result res = run(&g_fleet, 3000, 0, NULL, 0, NULL);
            assert_true(res.done);
            assert_true(res.min_gap >= 0.0f);
            assert_true(res.min_obs_gap >= 0.0f);
            steps += res.steps;
            float longest = 0.0f;
            for (int i = 0; i < 8; i++) {
                const nspp_agent *a = nspp_fleet_agent(&g_fleet, i);
                assert_int_equal(a->def.avoid.priority_mode, d.avoid.priority_mode);
                float sum = 0.0f;
                for (int k = 0; k < NSPP_TIS_COUNT; k++) {
                    assert_true(a->state_s[k] >= 0.0f);
                    sum += a->state_s[k];
                }
                assert_true(sum <= (float)res.steps * TICK + 1e-3f);
                longest = fmaxf(longest, sum);
            }
            /* The last robot in was counted every tick until its arrival. */
            assert_true(longest >= (float)(res.steps - 2) * TICK - 1e-2f);
        }
        printf("  circle8 %s priority: %d orders, %d steps in all, no overlap\n", mode ? "moving" : "path", N_CFG,
               steps);
    }
}

/* docs/paper.md#peer-lookahead with steering while driving (the throughput settings, moving
 * priority) on the kinematic integrator over a seeded sample of circle-8 orders: no
 * overlap, clear of the boundary, every robot arrives. */
static void test_fleet_circle8_peer_lookahead(void **state)
{
    (void)state;
    enum { N_CFG = 5 };
    int orders[N_CFG][8];
    uint32_t seed = 2021u;
    for (int c = 0; c < N_CFG; c++)
        seeded_order(orders[c], &seed);
    int steps = 0;
    float gap = 1e9f;
    for (int c = 0; c < N_CFG; c++) {
        nspp_fleet_def d;
        nspp_robot_def rs[8];
        circle_setup(&d, rs, orders[c], 8, false);
        d.avoid.priority_mode = NSPP_PRIORITY_MOVING;
        d.control.alpha_drive_rad = 0.5f;
        d.peer_lookahead_s = 0.2f;
        assert_int_equal(nspp_fleet_init(&g_fleet, &d), NSPP_OK);
        assert_float_equal(nspp_fleet_agent(&g_fleet, 0)->def.peer_lookahead_s, 0.2f, 0.0f);
        const run_result res = run(&g_fleet, 3000, 0, NULL, 0, NULL);
        assert_true(res.done);
        assert_true(res.min_gap >= 0.0f);
        assert_true(res.min_obs_gap >= 0.0f);
        steps += res.steps;
        gap = fminf(gap, res.min_gap);
    }
    printf("  circle8 lookahead 0.2 s + steering 0.5 rad: %d orders, %d steps in all, min gap %.2f px\n", N_CFG,
           steps, (double)gap);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_fleet_defaults),
        cmocka_unit_test(test_fleet_init_rejects_bad_input),
        cmocka_unit_test(test_fleet_sorts_by_priority_and_builds_views),
        cmocka_unit_test(test_fleet_mover_walks_back_and_forth),
        cmocka_unit_test(test_fleet_single_robot_round_trips),
        cmocka_unit_test(test_fleet_lower_robot_in_sector_stops_higher),
        cmocka_unit_test(test_fleet_no_route_waits_in_place),
        cmocka_unit_test(test_fleet_stall_on_parked_lower_robot_is_resolved),
        cmocka_unit_test(test_fleet_wait_cycle_is_detected_and_broken),
        cmocka_unit_test(test_fleet_dead_end_aisle_backs_off),
        cmocka_unit_test(test_fleet_moving_obstacle_is_avoided),
        cmocka_unit_test(test_fleet_fig9_round_trips),
        cmocka_unit_test(test_fleet_circle4_all_configurations),
        cmocka_unit_test(test_fleet_circle4_strict_ablation),
        cmocka_unit_test(test_fleet_circle8_seeded_sample),
        cmocka_unit_test(test_fleet_circle8_both_priority_modes),
        cmocka_unit_test(test_fleet_circle8_peer_lookahead),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
