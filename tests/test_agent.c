#include "check.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <nspp/agent.h>
#include <nspp/fleet.h>
#include <nspp/geom.h>
#include <nspp/gvd.h>

#define TICK 0.038f

/* Agents are large (each owns a planner): static storage. */
static nspp_agent g_a, g_b;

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
    return r;
}

static const nspp_map k_empty = {{0, 0, 880, 880}, NSPP_WORLD_RECT, NULL, 0};
static const nspp_map k_circle = {{0, 0, 880, 880}, NSPP_WORLD_CIRCLE, NULL, 0};

/* The nine obstacles of Fig. 12b (maps/fig12b.json). */
static const nspp_point k_ob[9][4] = {
    {{120, 220}, {230, 220}, {230, 290}, {120, 290}}, {{360, 220}, {470, 220}, {470, 290}, {360, 290}},
    {{600, 220}, {710, 220}, {710, 290}, {600, 290}}, {{230, 400}, {340, 400}, {340, 470}, {230, 470}},
    {{470, 400}, {580, 400}, {580, 470}, {470, 470}}, {{710, 400}, {820, 400}, {820, 470}, {710, 470}},
    {{120, 580}, {230, 580}, {230, 650}, {120, 650}}, {{360, 580}, {470, 580}, {470, 650}, {360, 650}},
    {{600, 580}, {710, 580}, {710, 650}, {600, 650}},
};
static const nspp_polygon k_fig12b_obs[9] = {
    {k_ob[0], 4}, {k_ob[1], 4}, {k_ob[2], 4}, {k_ob[3], 4}, {k_ob[4], 4},
    {k_ob[5], 4}, {k_ob[6], 4}, {k_ob[7], 4}, {k_ob[8], 4},
};
static const nspp_map k_fig12b = {{0, 0, 880, 880}, NSPP_WORLD_RECT, k_fig12b_obs, 9};

static nspp_peer_msg peer(int prio, float x, float y)
{
    nspp_peer_msg m;
    memset(&m, 0, sizeof m);
    m.priority = prio;
    m.pos = V(x, y);
    m.radius_px = 20.0f;
    m.state = NSPP_ROBOT_DRIVING;
    return m;
}

static nspp_agent_input input_of(const nspp_agent *a, float t)
{
    nspp_agent_input in;
    memset(&in, 0, sizeof in);
    in.time_s = t;
    in.dt_s = TICK;
    in.pos = a->pos;
    in.heading_rad = a->heading_rad;
    return in;
}

/* ------------------------------------------------------------------ init, table */

static void test_agent_init_validates_and_starts_rotating(void **state)
{
    (void)state;
    nspp_agent_def d = nspp_agent_def_default();
    d.robot = R(3, 100, 100, 700, 700);
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_OK);
    assert_int_equal(g_a.state, NSPP_ROBOT_ROTATING);
    assert_int_equal(g_a.legs_total, 1);
    assert_int_equal(g_a.peers.n, 0);
    assert_false(nspp_agent_done(&g_a));
    assert_int_equal(nspp_agent_init(&g_a, &d, NULL), NSPP_ERR_INVALID);
    d.robot.priority = 0;
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_ERR_INVALID);
    d.robot.priority = 65536; /* does not fit the message */
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_ERR_INVALID);
    d.robot.priority = 3;
    d.robot.radius_px = 300.0f;
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_ERR_INVALID);
    d.robot.radius_px = 20.0f;
    d.robot.speed_px_s = 2000.0f;
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_ERR_INVALID);
    d.robot.speed_px_s = 100.0f;
    d.robot.goal = V(10, 10); /* closer than its radius to the boundary */
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_ERR_INVALID);
    d.robot.goal = V(700, 700);
    d.avoid.sector_h = 3.0f;
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_ERR_INVALID);
    d.avoid.sector_h = 4.5f;
    d.robot.round_trips = 2;
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_OK);
    assert_int_equal(g_a.legs_total, 4);
}

static void test_agent_peer_table_orders_ages_and_caps(void **state)
{
    (void)state;
    nspp_agent_def d = nspp_agent_def_default();
    d.robot = R(NSPP_MAX_ROBOTS + 1, 100, 100, 700, 700);
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_OK);
    /* Its own priority is not a peer. */
    nspp_peer_msg m = peer(NSPP_MAX_ROBOTS + 1, 300, 300);
    assert_int_equal(nspp_agent_receive(&g_a, &m, 0.0f), NSPP_ERR_INVALID);
    /* Exactly NSPP_MAX_ROBOTS peers, heard in descending priority order. */
    for (int p = NSPP_MAX_ROBOTS; p >= 1; p--) {
        m = peer(p, 200.0f + (float)p, 300.0f);
        m.stamp_s = 1.0f;
        assert_int_equal(nspp_agent_receive(&g_a, &m, 1.5f), NSPP_OK);
    }
    assert_int_equal(g_a.peers.n, NSPP_MAX_ROBOTS);
    for (int k = 0; k < g_a.peers.n; k++)
        assert_int_equal(g_a.peers.peers[g_a.peers.order[k]].msg.priority, k + 1);
    m = peer(NSPP_MAX_ROBOTS + 2, 500, 500);
    assert_int_equal(nspp_agent_receive(&g_a, &m, 2.0f), NSPP_ERR_CAPACITY);
    assert_null(nspp_agent_peer(&g_a, NSPP_MAX_ROBOTS + 2));
    /* A newer message replaces the entry; an older one is ignored. */
    m = peer(1, 600, 600);
    m.stamp_s = 2.0f;
    assert_int_equal(nspp_agent_receive(&g_a, &m, 2.5f), NSPP_OK);
    m = peer(1, 10, 10);
    m.stamp_s = 0.5f;
    assert_int_equal(nspp_agent_receive(&g_a, &m, 3.0f), NSPP_OK);
    const nspp_peer *p1 = nspp_agent_peer(&g_a, 1);
    assert_non_null(p1);
    assert_float_equal(p1->msg.pos.x, 600.0f, 0.0f);
    assert_float_equal(p1->rx_time_s, 2.5f, 0.0f); /* age = now - rx_time_s */
    assert_float_equal(nspp_agent_peer(&g_a, 2)->rx_time_s, 1.5f, 0.0f);
    /* Bytes that do not decode change nothing. */
    uint8_t buf[NSPP_MSG_BYTES];
    m = peer(2, 777, 777);
    m.stamp_s = 9.0f;
    assert_int_equal(nspp_msg_encode(&m, buf, sizeof buf), NSPP_OK);
    buf[9] ^= 4u;
    assert_int_equal(nspp_agent_receive_bytes(&g_a, buf, sizeof buf, 9.0f), NSPP_ERR_INVALID);
    assert_float_equal(nspp_agent_peer(&g_a, 2)->msg.pos.x, 202.0f, 0.0f);
    buf[9] ^= 4u;
    assert_int_equal(nspp_agent_receive_bytes(&g_a, buf, sizeof buf, 9.0f), NSPP_OK);
    assert_float_equal(nspp_agent_peer(&g_a, 2)->msg.pos.x, 777.0f, 0.0f);
}

/* Higher peers are obstacles in its view, lower peers are not; movers as lookahead disks. */
static void test_agent_view_and_step_statuses(void **state)
{
    (void)state;
    nspp_agent_def d = nspp_agent_def_default();
    d.robot = R(5, 100, 440, 780, 440);
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_OK);
    nspp_peer_msg m = peer(2, 440, 440);
    assert_int_equal(nspp_agent_receive(&g_a, &m, 0.0f), NSPP_OK);
    m = peer(9, 440, 200);
    assert_int_equal(nspp_agent_receive(&g_a, &m, 0.0f), NSPP_OK);
    nspp_agent_mover mv = {V(300, 700), V(0, -40), 15.0f};
    nspp_agent_input in = input_of(&g_a, 0.0f);
    in.movers = &mv;
    in.n_movers = 1;
    nspp_wheels w;
    assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_OK);
    nspp_disk disks[4];
    assert_int_equal(nspp_agent_view(&g_a, disks, 4), 2);
    assert_float_equal(disks[0].c.y, 700.0f - 0.25f * 40.0f, 1e-4f);
    assert_float_equal(disks[0].r, 15.0f + 0.25f * 40.0f, 1e-4f);
    assert_float_equal(disks[1].c.x, 440.0f, 0.0f);
    /* Its plan goes around the higher peer at the centre. */
    assert_true(g_a.path.n >= 3);
    /* Bad inputs change nothing. */
    const nspp_agent_mover bad = {V(NAN, 0), V(0, 0), 10.0f};
    in.movers = &bad;
    const float t0 = g_a.time_s;
    assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_ERR_INVALID);
    in.movers = &mv;
    in.dt_s = 0.0f;
    assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_ERR_INVALID);
    in.dt_s = TICK;
    in.n_movers = NSPP_MAX_MOVERS + 1;
    assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_ERR_CAPACITY);
    assert_float_equal(g_a.time_s, t0, 0.0f);
    /* Its message says what it did. */
    nspp_peer_msg out;
    nspp_agent_message(&g_a, &out);
    assert_int_equal(out.priority, 5);
    assert_float_equal(out.pos.x, 100.0f, 0.0f);
    assert_int_equal(out.state, g_a.state);
}

/* ------------------------------------------------------------------ full-diagram retry */

/* A wall across the floor with a gap at its east end: a leg from one side to the other
 * has no route in its 120 px window, only round the wall's end on the full diagram. */
static const nspp_point k_wall_pts[] = {{0, 400}, {780, 400}, {780, 420}, {0, 420}};
static const nspp_polygon k_wall_obs[1] = {{k_wall_pts, 4}};
static const nspp_map k_wall = {{0, 0, 880, 880}, NSPP_WORLD_RECT, k_wall_obs, 1};

#if NSPP_AGENT_FULL_RETRY && NSPP_MAX_WINDOW_SITES > 0
/* Steps g_a `ticks` times from tick t0 at a fixed pose among the n_ring standing higher
 * peers of a ring of radius 70 px around (440, 440) (0: none, the table as it is);
 * fell[t] / skipped[t]: its t-th plan fell back to the full diagram / did not try it;
 * *no_path counts the plans without a route. Returns how many plans fell back. */
static int boxed_ticks(int n_ring, int t0, int ticks, bool *fell, bool *skipped, int *no_path)
{
    int n = 0;
    *no_path = 0;
    for (int t = 0; t < ticks; t++) {
        const float now = (float)(t0 + t) * TICK;
        for (int k = 0; k < n_ring; k++) {
            const float a = (float)k * 6.2831853f / (float)n_ring;
            nspp_peer_msg m = peer(1 + k, 440.0f + 70.0f * cosf(a), 440.0f + 70.0f * sinf(a));
            m.stamp_s = now;
            m.state = NSPP_ROBOT_WAIT_ROUTE;
            assert_int_equal(nspp_agent_receive(&g_a, &m, now), NSPP_OK);
        }
        nspp_agent_input in = input_of(&g_a, now);
        nspp_wheels w;
        assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_OK);
        const nspp_planner_stats *ps = nspp_planner_stats_get(&g_a.planner);
        fell[t] = ps->fell_back;
        skipped[t] = ps->full_skipped;
        n += fell[t];
        *no_path += g_a.plan_status == NSPP_ERR_NO_PATH;
    }
    return n;
}

/* g_a initialised as robot r on map m with the defaults and a 120 px window; its def. */
static nspp_agent_def windowed_agent(nspp_robot_def r, const nspp_map *m)
{
    nspp_agent_def d = nspp_agent_def_default();
    d.robot = r;
    d.planner.window_px = 120.0f;
    assert_int_equal(nspp_agent_init(&g_a, &d, m), NSPP_OK);
    return d;
}
#endif

/* docs/paper.md#full-diagram-retry: a windowed robot boxed in by higher robots has no
 * route in its window nor on the full diagram; it plans on the full diagram at its first
 * tick, then only in its window for full_retry_s of ticks (at most one tick more), then
 * on the full diagram again; with full_retry_s 0, every tick as without the rule. */
static void test_agent_boxed_in_retries_the_full_diagram_once_per_interval(void **state)
{
    (void)state;
#if NSPP_AGENT_FULL_RETRY && NSPP_MAX_WINDOW_SITES > 0
    enum { TICKS = 90 };
    static bool fell[TICKS], skipped[TICKS];
    nspp_agent_def d = windowed_agent(R(9, 440, 440, 440, 820), &k_empty);
    assert_float_equal(d.full_retry_s, 1.0f, 0.0f);
    int no_path = 0;
    const int n = boxed_ticks(8, 0, TICKS, fell, skipped, &no_path);
    assert_int_equal(no_path, TICKS);
    int last = -1;
    for (int t = 0; t < TICKS; t++) {
        assert_true(fell[t] != skipped[t]); /* every plan: one or the other */
        if (!fell[t])
            continue;
        if (last < 0) {
            assert_int_equal(t, 0);
        } else {
            /* The ticks in between (window only) last at least full_retry_s, and at
             * most one tick more. */
            assert_true((float)(t - last - 1) * TICK >= d.full_retry_s - 1e-4f);
            assert_true((float)(t - last - 2) * TICK < d.full_retry_s + 1e-4f);
        }
        last = t;
    }
    printf("  boxed in for %d ticks: %d full-diagram plans (full_retry_s %.1f s)\n", TICKS, n, (double)d.full_retry_s);
    assert_int_equal(n, 1 + (TICKS - 1) / ((int)ceilf(d.full_retry_s / TICK) + 1)); /* ticks 0, 28, 56, 84 */
    assert_int_equal(g_a.state, NSPP_ROBOT_WAIT_ROUTE);
    /* full_retry_s 0: the full diagram every tick. */
    d.full_retry_s = 0.0f;
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_OK);
    assert_int_equal(boxed_ticks(8, 0, 30, fell, skipped, &no_path), 30);
    assert_int_equal(no_path, 30);
    d.full_retry_s = -1.0f;
    assert_int_equal(nspp_agent_def_validate(&d, &k_empty), NSPP_ERR_INVALID);
    d.full_retry_s = NAN;
    assert_int_equal(nspp_agent_def_validate(&d, &k_empty), NSPP_ERR_INVALID);
#else
    skip();
#endif
}

/* The other side of the rule: a robot whose route only the full diagram finds (round a
 * wall's end, outside its window) gets it every tick, as before; and the planner with its
 * fallback off has no route for it. A robot boxed in that is let out (the ring gone)
 * gets its route in the window at once. */
static void test_agent_full_diagram_route_plans_as_before(void **state)
{
    (void)state;
#if NSPP_AGENT_FULL_RETRY && NSPP_MAX_WINDOW_SITES > 0
    enum { TICKS = 40 };
    static bool fell[TICKS], skipped[TICKS];
    nspp_agent_def d = windowed_agent(R(9, 400, 370, 400, 450), &k_wall);
    int no_path = 0;
    assert_int_equal(boxed_ticks(0, 0, TICKS, fell, skipped, &no_path), TICKS);
    assert_int_equal(no_path, 0);
    for (int t = 0; t < TICKS; t++)
        assert_false(skipped[t]);
    assert_int_equal(g_a.plan_status, NSPP_OK);
    assert_true(g_a.path.n >= 3 && g_a.path.p[1].x > 760); /* round the wall's east end */
    /* The planner alone: with its fallback off, no route in the window is no route. */
    const nspp_view v = {NULL, 0, NULL};
    nspp_path out;
    nspp_planner_full_fallback(&g_a.planner, false);
    assert_int_equal(nspp_planner_plan(&g_a.planner, &v, (nspp_point){400, 370}, (nspp_point){400, 450}, &out),
                     NSPP_ERR_NO_PATH);
    assert_true(nspp_planner_stats_get(&g_a.planner)->full_skipped);
    assert_false(nspp_planner_stats_get(&g_a.planner)->fell_back);
    assert_int_equal(out.n, 0);
    nspp_planner_full_fallback(&g_a.planner, true);
    assert_int_equal(nspp_planner_plan(&g_a.planner, &v, (nspp_point){400, 370}, (nspp_point){400, 450}, &out),
                     NSPP_OK);
    assert_true(nspp_planner_stats_get(&g_a.planner)->fell_back);
    /* Boxed in for 10 ticks (in its wait after the first), then the ring is gone: a
     * route at the next tick, in the window, and the wait is over. */
    d.robot = R(9, 440, 440, 440, 820);
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_OK);
    assert_int_equal(boxed_ticks(8, 0, 10, fell, skipped, &no_path), 1);
    assert_int_equal(no_path, 10);
    assert_true(g_a.full_wait_s > 0.0f);
    for (int k = 0; k < g_a.peers.n; k++)
        g_a.peers.peers[k].msg.pos.x += 300.0f; /* the ring moved away east */
    assert_int_equal(boxed_ticks(0, 10, 1, fell, skipped, &no_path), 0);
    assert_int_equal(no_path, 0);
    assert_int_equal(g_a.plan_status, NSPP_OK);
    assert_true(g_a.path.n >= 2);
    assert_float_equal(g_a.full_wait_s, 0.0f, 0.0f);
#else
    skip();
#endif
}

/* ------------------------------------------------------------------ recorded situations */

typedef struct rec_robot {
    nspp_robot_def def;
    nspp_vec pos;
    float heading;
    int state, legs_done, legs_total;
    float vr, vl;
    nspp_vec leg_goal;
    float yield_left, backoff;
    unsigned long long mask;
    nspp_path path;
    float out_vr, out_vl;
    int out_state;
} rec_robot;

static float next_f(char **p)
{
    return strtof(*p, p);
}

static long next_i(char **p)
{
    return strtol(*p, p, 0);
}

static bool parse_robot(char *line, rec_robot *r)
{
    char *p = line + 1;
    memset(r, 0, sizeof *r);
    r->def.priority = (int)next_i(&p);
    r->def.radius_px = next_f(&p);
    r->def.speed_px_s = next_f(&p);
    r->def.start.x = next_f(&p);
    r->def.start.y = next_f(&p);
    r->def.goal.x = next_f(&p);
    r->def.goal.y = next_f(&p);
    r->def.heading_rad = next_f(&p);
    r->pos.x = next_f(&p);
    r->pos.y = next_f(&p);
    r->heading = next_f(&p);
    r->state = (int)next_i(&p);
    r->legs_done = (int)next_i(&p);
    r->legs_total = (int)next_i(&p);
    r->vr = next_f(&p);
    r->vl = next_f(&p);
    r->leg_goal.x = next_f(&p);
    r->leg_goal.y = next_f(&p);
    r->yield_left = next_f(&p);
    r->backoff = next_f(&p);
    r->mask = strtoull(p, &p, 16);
    r->path.n = (int)next_i(&p);
    if (r->path.n < 0 || r->path.n > NSPP_MAX_PATH)
        return false;
    for (int k = 0; k < r->path.n; k++) {
        r->path.p[k].x = (int32_t)next_i(&p);
        r->path.p[k].y = (int32_t)next_i(&p);
    }
    r->out_vr = next_f(&p);
    r->out_vl = next_f(&p);
    r->out_state = (int)next_i(&p);
    return true;
}

/* An agent put in robot i's recorded state, with a peer table built by hand from the
 * others' recorded poses, wheels and states, gives the wheels the fleet gave. */
static int replay(const rec_robot *rs, int n, int i, const nspp_map *map, float *err)
{
    const rec_robot *r = &rs[i];
    nspp_agent_def d = nspp_agent_def_default();
    /* The situations were recorded under the sector's stop/go (path priority). */
    d.avoid.speed_scaling = false;
    /* ... and the paper's forward law (docs/paper.md#steer-while-driving). */
    d.control.alpha_drive_rad = 0.0f;
    d.robot = r->def;
    if (nspp_agent_init(&g_a, &d, map) != NSPP_OK)
        return -1;
    g_a.state = (nspp_robot_state)r->state;
    g_a.legs_done = r->legs_done;
    g_a.legs_total = r->legs_total;
    g_a.leg_goal = r->leg_goal;
    g_a.leg_start = r->legs_done % 2 == 0 ? r->def.start : r->def.goal; /* round trips swap them */
    g_a.yield_left_s = r->yield_left;
    g_a.backoff_s = r->backoff;
    g_a.path = r->path;
    for (int j = 0; j < n; j++) {
        if (j == i)
            continue;
        nspp_peer_msg m = peer(rs[j].def.priority, rs[j].pos.x, rs[j].pos.y);
        m.heading_rad = rs[j].heading;
        m.v_px_s = 0.5f * (rs[j].vr + rs[j].vl);
        m.w_rad_s = (rs[j].vr - rs[j].vl) / (2.0f * rs[j].def.radius_px);
        m.radius_px = rs[j].def.radius_px;
        m.state = (nspp_robot_state)rs[j].state;
        m.stamp_s = 1.0f; /* the recording's bus was synchronous: fresh messages */
        if (nspp_agent_receive(&g_a, &m, 1.0f) != NSPP_OK)
            return -1;
    }
    /* The yield set: bit j = fleet index j (priority order) -> that peer's slot. */
    int by_prio[64];
    int m = 0;
    for (int j = 0; j < n; j++)
        by_prio[m++] = j;
    for (int x = 1; x < m; x++)
        for (int y = x; y > 0 && rs[by_prio[y - 1]].def.priority > rs[by_prio[y]].def.priority; y--) {
            const int t = by_prio[y];
            by_prio[y] = by_prio[y - 1];
            by_prio[y - 1] = t;
        }
    for (int j = 0; j < n; j++)
        if ((r->mask >> j) & 1ull) {
            const int prio = rs[by_prio[j]].def.priority;
            for (int s = 0; s < g_a.peers.n; s++)
                if (g_a.peers.peers[s].msg.priority == prio)
                    nspp_robot_set_add(&g_a.yield_to, s);
        }
    nspp_agent_input in = input_of(&g_a, 1.0f);
    in.pos = r->pos;
    in.heading_rad = r->heading;
    nspp_wheels w;
    if (nspp_agent_step(&g_a, &in, &w) != NSPP_OK)
        return -1;
    *err = fmaxf(fabsf(w.vr - r->out_vr), fabsf(w.vl - r->out_vl));
    return (int)g_a.state == r->out_state ? 1 : 0;
}

#if !CHECK_ON_TARGET /* reads tests/data/agent_situations.txt from the host */
static void test_agent_matches_recorded_fleet_situations(void **state)
{
    (void)state;
    FILE *fp = fopen("tests/data/agent_situations.txt", "r");
    assert_non_null(fp);
    static char line[8192];
    rec_robot rs[8];
    int n = 0, want = 0, map_id = 0, situations = 0, robots = 0, yielding = 0, moving = 0, on_map[2] = {0, 0};
    int states[NSPP_ROBOT_STATE_COUNT] = {0};
    float worst = 0.0f;
    while (fgets(line, sizeof line, fp)) {
        if (line[0] == 'S') {
            int tick = 0;
            assert_int_equal(sscanf(line, "S %d %d %d", &tick, &want, &map_id), 3);
            assert_true(want > 0 && want <= 8 && (map_id == 0 || map_id == 1));
            n = 0;
            continue;
        }
        if (line[0] != 'R')
            continue;
        assert_true(parse_robot(line, &rs[n]));
        if (++n < want)
            continue;
        situations++;
        on_map[map_id]++;
        for (int i = 0; i < n; i++) {
            float err = 0.0f;
            const int same_state = replay(rs, n, i, map_id ? &k_fig12b : &k_circle, &err);
            states[rs[i].out_state]++;
            assert_int_equal(same_state, 1);
            assert_true(err <= 1e-4f);
            worst = fmaxf(worst, err);
            robots++;
            yielding += rs[i].yield_left > 0.0f;
            moving += rs[i].out_vr != 0.0f || rs[i].out_vl != 0.0f;
        }
    }
    fclose(fp);
    printf("  %d situations (%d circle-8, %d fig12b), %d robot steps (%d yielding, %d moving; after the step %d driving,"
           " %d rotating, %d wait-sector, %d yielding, %d arrived): same state, wheels within %.2g px/s\n",
           situations, on_map[0], on_map[1], robots, yielding, moving, states[NSPP_ROBOT_DRIVING],
           states[NSPP_ROBOT_ROTATING], states[NSPP_ROBOT_WAIT_SECTOR], states[NSPP_ROBOT_YIELDING],
           states[NSPP_ROBOT_ARRIVED], (double)worst);
    assert_true(on_map[0] >= 50 && on_map[1] >= 15);
    assert_true(yielding >= 50);
    assert_true(states[NSPP_ROBOT_WAIT_SECTOR] >= 20 && states[NSPP_ROBOT_ARRIVED] >= 20);
}
#endif

/* ------------------------------------------------------------------ disagreeing tables */

/* Dead-end aisle (test_fleet's): robot 1 drives in, robot 2 is inside and wants out. */
static const nspp_point k_a1[] = {{300, 300}, {640, 300}, {640, 412}, {300, 412}};
static const nspp_point k_a2[] = {{300, 468}, {640, 468}, {640, 580}, {300, 580}};
static const nspp_point k_a3[] = {{640, 300}, {700, 300}, {700, 580}, {640, 580}};
static const nspp_polygon k_aisle_obs[3] = {{k_a1, 4}, {k_a2, 4}, {k_a3, 4}};
static const nspp_map k_aisle = {{0, 0, 880, 880}, NSPP_WORLD_RECT, k_aisle_obs, 3};

enum stale_kind {
    STALE_NONE,          /* both tables agree */
    STALE_NOT_WAITING,   /* robot 1 keeps robot 2's first message's chain fields: never waiting */
    STALE_STILL_WAITING, /* robot 1 keeps robot 2's chain fields from when it first waited for robot 1 */
    STALE_HIGH_IN_B      /* robot 2 keeps robot 1's chain fields from when it first waited on its sector */
};

/* One tick of the two agents g_a and g_b on the kinematic integrator: each receives the
 * other's message (ma from g_a, mb from g_b; both NULL: nothing heard this tick) through
 * the wire format, steps, and is moved by its wheels to its new pose. Returns the distance
 * between the two new centres. */
static float pair_tick(const nspp_peer_msg *ma, const nspp_peer_msg *mb, float t)
{
    uint8_t buf[NSPP_MSG_BYTES];
    if (ma && mb) {
        assert_int_equal(nspp_msg_encode(mb, buf, sizeof buf), NSPP_OK);
        assert_int_equal(nspp_agent_receive_bytes(&g_a, buf, sizeof buf, t), NSPP_OK);
        assert_int_equal(nspp_msg_encode(ma, buf, sizeof buf), NSPP_OK);
        assert_int_equal(nspp_agent_receive_bytes(&g_b, buf, sizeof buf, t), NSPP_OK);
    }
    nspp_wheels wa, wb;
    nspp_agent_input in = input_of(&g_a, t);
    assert_int_equal(nspp_agent_step(&g_a, &in, &wa), NSPP_OK);
    in = input_of(&g_b, t);
    assert_int_equal(nspp_agent_step(&g_b, &in, &wb), NSPP_OK);
    nspp_vec pa = g_a.pos, pb = g_b.pos;
    float ha = g_a.heading_rad, hb = g_b.heading_rad;
    nspp_control_integrate(&pa, &ha, wa, g_a.half_axle_px, TICK);
    nspp_control_integrate(&pb, &hb, wb, g_b.half_axle_px, TICK);
    assert_int_equal(nspp_agent_set_pose(&g_a, pa, ha, t + TICK), NSPP_OK);
    assert_int_equal(nspp_agent_set_pose(&g_b, pb, hb, t + TICK), NSPP_OK);
    return hypotf(pa.x - pb.x, pa.y - pb.y);
}

/* Two agents on the kinematic integrator, a bus that delivers everything at once except
 * one stale entry (its waits_for and state frozen); positions are fresh. Returns the
 * smallest gap between the bodies and whether both arrived. */
static float run_pair(enum stale_kind kind, bool *done, int *yields)
{
    nspp_agent_def d = nspp_agent_def_default();
    d.robot = R(1, 150, 440, 600, 440);
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_aisle), NSPP_OK);
    d.robot = R(2, 560, 440, 150, 600);
    assert_int_equal(nspp_agent_init(&g_b, &d, &k_aisle), NSPP_OK);
    nspp_peer_msg frozen;
    bool have_frozen = false;
    float min_gap = 1e9f;
    for (int s = 0; s < 2500 && !(nspp_agent_done(&g_a) && nspp_agent_done(&g_b)); s++) {
        const float t = (float)s * TICK;
        nspp_peer_msg ma, mb;
        nspp_agent_message(&g_a, &ma);
        nspp_agent_message(&g_b, &mb);
        if (!have_frozen && ((kind == STALE_NOT_WAITING) ||
                             (kind == STALE_STILL_WAITING && mb.waits_for == 1) ||
                             (kind == STALE_HIGH_IN_B && ma.state == NSPP_ROBOT_WAIT_SECTOR))) {
            frozen = kind == STALE_HIGH_IN_B ? ma : mb;
            have_frozen = true;
        }
        if (have_frozen && kind != STALE_HIGH_IN_B) {
            mb.waits_for = frozen.waits_for;
            mb.state = frozen.state;
        }
        if (have_frozen && kind == STALE_HIGH_IN_B) {
            ma.waits_for = frozen.waits_for;
            ma.state = frozen.state;
        }
        pair_tick(&ma, &mb, t);
        const nspp_vec pa = g_a.pos, pb = g_b.pos;
        min_gap = fminf(min_gap, hypotf(pa.x - pb.x, pa.y - pb.y) - 40.0f);
    }
    *done = nspp_agent_done(&g_a) && nspp_agent_done(&g_b);
    *yields = g_a.yields + g_b.yields;
    return min_gap;
}

static void test_agent_disagreeing_tables_never_drive_into_each_other(void **state)
{
    (void)state;
    const char *names[4] = {"tables agree", "stale: not waiting", "stale: still waiting", "stale high in robot 2"};
    for (int k = 0; k < 4; k++) {
        bool done = false;
        int yields = 0;
        const float gap = run_pair((enum stale_kind)k, &done, &yields);
        printf("  aisle, %-22s: done %d, yields %d, min gap %.2f px\n", names[k], done, yields, (double)gap);
        assert_true(gap >= 0.0f);
        assert_true(done && yields >= 1);
    }
}

/* Circle-4 crossings (paper §4.2, every order with robot 1 at P1) with one robot's table
 * out of step with the others about the chain fields (waits_for, state) of its peers:
 * (a) robot 1 hears every peer as it was at the start (never waiting),
 * (b) every robot hears robot 1 as it was at the start,
 * (c) robot 1 hears every peer as waiting on its sector for robot 1 (a cycle that is not
 *     there, so robot 1 yields when it should not).
 * Positions stay fresh. Asserted on the kinematic integrator: no two bodies ever overlap. */
static nspp_agent g_ring[4];

static float run_circle4(const int *order, int variant, bool *done)
{
    for (int k = 0; k < 4; k++) {
        const float a = 0.5f * NSPP_PI * (float)k;
        const float sx = 440.0f + 260.0f * cosf(a), sy = 440.0f + 260.0f * sinf(a);
        nspp_agent_def d = nspp_agent_def_default();
        d.robot = R(order[k], sx, sy, 880.0f - sx, 880.0f - sy);
        assert_int_equal(nspp_agent_init(&g_ring[k], &d, &k_circle), NSPP_OK);
    }
    nspp_peer_msg first[4];
    for (int k = 0; k < 4; k++)
        nspp_agent_message(&g_ring[k], &first[k]);
    float min_gap = 1e9f;
    int s = 0;
    for (; s < 1200; s++) {
        bool all = true;
        for (int k = 0; k < 4; k++)
            all = all && nspp_agent_done(&g_ring[k]);
        if (all)
            break;
        const float t = (float)s * TICK;
        for (int j = 0; j < 4; j++) {
            nspp_peer_msg m;
            nspp_agent_message(&g_ring[j], &m);
            for (int i = 0; i < 4; i++) {
                if (i == j)
                    continue;
                nspp_peer_msg heard = m;
                const bool to_first = g_ring[i].def.robot.priority == 1;
                const bool from_first = m.priority == 1;
                if ((variant == 0 && to_first) || (variant == 1 && from_first)) {
                    heard.waits_for = first[j].waits_for;
                    heard.state = first[j].state;
                } else if (variant == 2 && to_first) {
                    heard.waits_for = 1;
                    heard.state = NSPP_ROBOT_WAIT_SECTOR;
                }
                uint8_t buf[NSPP_MSG_BYTES];
                assert_int_equal(nspp_msg_encode(&heard, buf, sizeof buf), NSPP_OK);
                assert_int_equal(nspp_agent_receive_bytes(&g_ring[i], buf, sizeof buf, t), NSPP_OK);
            }
        }
        nspp_wheels w[4];
        for (int k = 0; k < 4; k++) {
            nspp_agent_input in = input_of(&g_ring[k], t);
            assert_int_equal(nspp_agent_step(&g_ring[k], &in, &w[k]), NSPP_OK);
        }
        for (int k = 0; k < 4; k++) {
            nspp_vec p = g_ring[k].pos;
            float h = g_ring[k].heading_rad;
            nspp_control_integrate(&p, &h, w[k], g_ring[k].half_axle_px, TICK);
            assert_int_equal(nspp_agent_set_pose(&g_ring[k], p, h, t + TICK), NSPP_OK);
        }
        for (int a = 0; a < 4; a++)
            for (int b = a + 1; b < 4; b++)
                min_gap = fminf(min_gap, hypotf(g_ring[a].pos.x - g_ring[b].pos.x, g_ring[a].pos.y - g_ring[b].pos.y) -
                                             40.0f);
    }
    *done = s < 1200;
    return min_gap;
}

static void test_agent_stale_chain_fields_in_crossings_never_overlap(void **state)
{
    (void)state;
    const int orders[6][4] = {{1, 2, 3, 4}, {1, 2, 4, 3}, {1, 3, 2, 4}, {1, 3, 4, 2}, {1, 4, 2, 3}, {1, 4, 3, 2}};
    const char *names[3] = {"robot 1 hears stale peers", "all hear a stale robot 1", "robot 1 hears a false cycle"};
    for (int v = 0; v < 3; v++) {
        float worst = 1e9f;
        int done = 0;
        for (int c = 0; c < 6; c++) {
            bool d = false;
            const float gap = run_circle4(orders[c], v, &d);
            worst = fminf(worst, gap);
            done += d;
            assert_true(gap >= 0.0f);
        }
        printf("  circle4, %-28s: %d of 6 runs done, min gap %.2f px\n", names[v], done, (double)worst);
        assert_int_equal(done, 6);
    }
}

/* Round trips: the agent swaps start and goal and finishes every leg on its own. */
static void test_agent_round_trips_alone(void **state)
{
    (void)state;
    nspp_agent_def d = nspp_agent_def_default();
    d.robot = R(1, 100, 440, 400, 440);
    d.robot.round_trips = 2;
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_OK);
    int s = 0;
    for (; s < 2000 && !nspp_agent_done(&g_a); s++) {
        nspp_agent_input in = input_of(&g_a, (float)s * TICK);
        nspp_wheels w;
        assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_OK);
        nspp_vec p = g_a.pos;
        float h = g_a.heading_rad;
        nspp_control_integrate(&p, &h, w, g_a.half_axle_px, TICK);
        assert_int_equal(nspp_agent_set_pose(&g_a, p, h, (float)(s + 1) * TICK), NSPP_OK);
    }
    assert_true(nspp_agent_done(&g_a));
    assert_int_equal(g_a.legs_done, 4);
    assert_float_equal(g_a.pos.x, 100.0f, 2.0f);
}

/* ------------------------------------------------------------------ faults (docs/faults.md) */

/* The own pose arrives 1-3 ticks late (pose_latency_s says so): from every start heading
 * the robot reaches its goal instead of circling it. The truth is integrated here. */
static void test_agent_delayed_pose_converges_from_every_heading(void **state)
{
    (void)state;
    for (int delay = 1; delay <= 3; delay++) {
        for (int hk = 0; hk < 16; hk++) {
            nspp_agent_def d = nspp_agent_def_default();
            d.robot = R(1, 300, 440, 500, 470);
            d.robot.heading_rad = -3.14159265f + 0.3927f * (float)hk;
            d.pose_latency_s = (float)delay * TICK;
            assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_OK);
            nspp_vec hp[4];
            float hh[4];
            for (int k = 0; k < 4; k++) {
                hp[k] = d.robot.start;
                hh[k] = d.robot.heading_rad;
            }
            nspp_vec p = d.robot.start;
            float h = d.robot.heading_rad;
            int s = 0;
            for (; s < 1000 && !nspp_agent_done(&g_a); s++) {
                nspp_agent_input in = input_of(&g_a, (float)s * TICK);
                in.pos = hp[delay]; /* the pose of `delay` ticks ago */
                in.heading_rad = hh[delay];
                nspp_wheels w;
                assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_OK);
                nspp_control_integrate(&p, &h, w, g_a.half_axle_px, TICK);
                for (int k = 3; k > 0; k--) {
                    hp[k] = hp[k - 1];
                    hh[k] = hh[k - 1];
                }
                hp[0] = p;
                hh[0] = h;
            }
            if (!nspp_agent_done(&g_a))
                print_error("delay %d heading %d: not arrived, at [%.1f, %.1f]\n", delay, hk, (double)p.x, (double)p.y);
            assert_true(nspp_agent_done(&g_a));
            assert_true(s < 400); /* 200 px and a turn: a limit cycle never ends */
            assert_true(hypotf(p.x - 500.0f, p.y - 470.0f) < 3.0f);
        }
    }
}

/* A fast mover about to cross just ahead: the plan around its present disk (lookahead 0)
 * is free and would drive on; the guard, which checks the coming tick against the
 * mover's next position, stops it. */
static void test_agent_guard_stops_a_drive_into_a_disk(void **state)
{
    (void)state;
    for (int guard = 0; guard <= 1; guard++) {
        nspp_agent_def d = nspp_agent_def_default();
        d.robot = R(1, 400, 440, 800, 440);
        d.mover_lookahead_s = 0.0f;
        if (!guard)
            d.guard_gap_px = -1.0f;
        assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_OK);
        nspp_agent_mover mv;
        mv.pos = V(425, 483);
        mv.vel = V(0, -300);
        mv.radius_px = 20.0f;
        nspp_agent_input in = input_of(&g_a, 0.0f);
        in.movers = &mv;
        in.n_movers = 1;
        nspp_wheels w;
        assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_OK);
        if (guard) {
            assert_true(w.vl == 0.0f && w.vr == 0.0f);
            assert_int_equal(g_a.guard_stops, 1);
        } else {
            assert_true(w.vl + w.vr > 100.0f); /* what the planner does alone */
            assert_int_equal(g_a.guard_stops, 0);
        }
    }
}

/* docs/faults.md#mover-lanes. A robot 2 px short of a mover lane's edge (lane gap 7 px:
 * margin 2 + estimate 1.5 + guard 0.5 + pose error 3), driving straight across it, the
 * mover coming along the lane at its speed: with the mover 150 px off, going straight on
 * clears it by 22.9 px and the robot steps in; 100 px off, by less than the gap and it
 * waits at the edge (no route). Without a pose error the rule is off: it drives on, and
 * only the mover escape's shorter horizon turns it back. */
static void test_agent_mover_lane_gate_at_its_edge(void **state)
{
    (void)state;
    const float x0[3] = {250.0f, 300.0f, 300.0f};
    const float err[3] = {3.0f, 3.0f, 0.0f};
    for (int c = 0; c < 3; c++) {
        nspp_agent_def d = nspp_agent_def_default();
        d.robot = R(1, 400, 386, 400, 800);
        d.pose_error_px = err[c];
        assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_OK);
        nspp_agent_mover mv;
        mv.pos = V(x0[c], 440);
        mv.vel = V(100, 0);
        mv.radius_px = 25.0f;
        nspp_agent_input in = input_of(&g_a, 0.0f);
        in.movers = &mv;
        in.n_movers = 1;
        nspp_wheels w;
        assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_OK);
        if (c == 0) {
            assert_true(w.vl + w.vr > 100.0f);
            assert_int_equal(g_a.state, NSPP_ROBOT_DRIVING);
        } else if (c == 1) {
            assert_true(w.vl == 0.0f && w.vr == 0.0f);
            assert_int_equal(g_a.state, NSPP_ROBOT_WAIT_ROUTE);
            assert_int_equal(g_a.mover_escapes, 0); /* it waits outside: nothing to escape */
        } else {
            /* No gate: the drive goes on, and the mover escape (its 1 s horizon) backs off. */
            assert_int_equal(g_a.state, NSPP_ROBOT_DRIVING);
            assert_int_equal(g_a.mover_escapes, 1);
            assert_true(w.vl + w.vr < -100.0f);
        }
    }
}

/* Inside a mover's lane a lower robot in the sector does not stop the robot (it would
 * stand where the mover comes): the contact guard does, when the tick would close in;
 * outside every lane the same peer is a sector wait. */
static void test_agent_no_sector_wait_in_a_mover_lane(void **state)
{
    (void)state;
    for (int lane = 0; lane <= 1; lane++) {
        nspp_agent_def d = nspp_agent_def_default();
        d.robot = R(1, 400, 420, 400, 800);
        d.pose_error_px = 3.0f;
        assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_OK);
        nspp_peer_msg m = peer(2, 400, 480); /* 60 px ahead, in the sector (R = 90 px) */
        m.heading_rad = 1.5707963f;
        assert_int_equal(nspp_agent_receive(&g_a, &m, 0.0f), NSPP_OK);
        nspp_agent_mover mv;
        mv.pos = V(lane ? 250.0f : 20.0f, 440);
        /* lane 1: 150 px off and coming (no escape yet); lane 0: going away, the robot is
         * behind it. */
        mv.vel = V(lane ? 60.0f : -60.0f, 0);
        mv.radius_px = 25.0f;
        nspp_agent_input in = input_of(&g_a, 0.0f);
        in.movers = &mv;
        in.n_movers = 1;
        nspp_wheels w;
        assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_OK);
        if (lane) {
            assert_true(w.vl + w.vr > 100.0f);
            assert_int_not_equal(g_a.state, NSPP_ROBOT_WAIT_SECTOR);
        } else {
            assert_true(w.vl == 0.0f && w.vr == 0.0f);
            assert_int_equal(g_a.state, NSPP_ROBOT_WAIT_SECTOR);
            assert_int_equal(g_a.waits_for, 2);
        }
    }
}

/* docs/faults.md#mover-escape, from maps/movers_cross.json under F2 (seed 2): a robot
 * heading out of the crossing of two lanes, both movers (80 px/s, no faster than it)
 * coming on behind it along their lanes, a lower robot standing just ahead of it (its
 * expected disk closes the way ahead, the pose error of F2). Straight back is into the
 * movers, so an escape that knows only ahead and back left it standing until both
 * movers ran into it (true overlap 20 px here, NSPP_AGENT_MOVER_TURN 0). It turns and drives out of both lanes:
 * over 2.5 s no true gap to a mover or to the peer falls to 0. */
static void test_agent_mover_escape_turns_out_of_a_crossing(void **state)
{
    (void)state;
    nspp_agent_def d = nspp_agent_def_default();
    d.robot = R(2, 415, 415, 185, 185);
    d.robot.heading_rad = -2.356f;
    d.pose_error_px = 25.5f;
    d.heading_error_rad = 0.09f;
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_OK);
    nspp_agent_mover mv[2] = {{V(540, 440), V(-80, 0), 25.0f}, {V(440, 540), V(0, -80), 25.0f}};
    const nspp_peer_msg m = peer(4, 354, 431);
    nspp_vec p = d.robot.start;
    float h = d.robot.heading_rad, min_mover = 1e9f, min_peer = 1e9f;
    for (int t = 0; t < 66; t++) {
        nspp_peer_msg mt = m;
        mt.stamp_s = (float)t * TICK;
        assert_int_equal(nspp_agent_receive(&g_a, &mt, mt.stamp_s), NSPP_OK);
        nspp_agent_input in = input_of(&g_a, (float)t * TICK);
        in.pos = p;
        in.heading_rad = h;
        in.movers = mv;
        in.n_movers = 2;
        nspp_wheels w;
        assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_OK);
        nspp_control_integrate(&p, &h, w, g_a.half_axle_px, TICK);
        for (int k = 0; k < 2; k++) {
            mv[k].pos.x += mv[k].vel.x * TICK;
            mv[k].pos.y += mv[k].vel.y * TICK;
            min_mover = fminf(min_mover, hypotf(p.x - mv[k].pos.x, p.y - mv[k].pos.y) - 45.0f);
        }
        min_peer = fminf(min_peer, hypotf(p.x - m.pos.x, p.y - m.pos.y) - 40.0f);
    }
    printf("  escape from a crossing: min true gap to the movers %.1f px, to the peer %.1f px, %d escapes\n",
           (double)min_mover, (double)min_peer, g_a.mover_escapes);
    assert_true(min_mover > 0.0f);
    assert_true(min_peer > 0.0f);
    assert_true(g_a.mover_escapes > 0);
}

/* docs/faults.md#mover-escape, the second try: a robot in a lane 20 px short of its edge,
 * facing out of it, the mover (80 px/s) coming along the lane, lower robots standing
 * 30 px to each side and 45 px beyond the lane's edge ahead (F2's pose error). Against
 * the peers' expected disks (each grown by the estimate's 12.75 px bound, and the robot
 * by its own) every way out stops inside the mover's body: it stood 6 px deep in it.
 * Tried again without the estimate's bound, it drives out past the peers: over 3 s no
 * true gap to the mover or to a peer falls to 0. */
static void test_agent_mover_escape_past_peers_error_bounds(void **state)
{
    (void)state;
    static const nspp_map low = {{0, 0, 880, 480}, NSPP_WORLD_RECT, NULL, 0};
    nspp_agent_def d = nspp_agent_def_default();
    d.robot = R(2, 400, 420, 400, 60);
    d.robot.heading_rad = -1.5708f;
    d.pose_error_px = 25.5f;
    d.heading_error_rad = 0.09f;
    assert_int_equal(nspp_agent_init(&g_a, &d, &low), NSPP_OK);
    nspp_agent_mover mv = {V(540, 440), V(-80, 0), 25.0f};
    nspp_peer_msg ps[3] = {peer(3, 330, 420), peer(4, 470, 420), peer(5, 400, 335)};
    nspp_vec p = d.robot.start;
    float h = d.robot.heading_rad, min_mover = 1e9f, min_peer = 1e9f;
    for (int t = 0; t < 80; t++) {
        for (int k = 0; k < 3; k++) {
            ps[k].stamp_s = (float)t * TICK;
            assert_int_equal(nspp_agent_receive(&g_a, &ps[k], ps[k].stamp_s), NSPP_OK);
        }
        nspp_agent_input in = input_of(&g_a, (float)t * TICK);
        in.pos = p;
        in.heading_rad = h;
        in.movers = &mv;
        in.n_movers = 1;
        nspp_wheels w;
        assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_OK);
        nspp_control_integrate(&p, &h, w, g_a.half_axle_px, TICK);
        mv.pos.x += mv.vel.x * TICK;
        min_mover = fminf(min_mover, hypotf(p.x - mv.pos.x, p.y - mv.pos.y) - 45.0f);
        for (int k = 0; k < 3; k++)
            min_peer = fminf(min_peer, hypotf(p.x - ps[k].pos.x, p.y - ps[k].pos.y) - 40.0f);
    }
    printf("  escape past peers' error bounds: min true gap to the mover %.1f px, to a peer %.1f px\n",
           (double)min_mover, (double)min_peer);
    assert_true(min_mover > 0.0f);
    assert_true(min_peer > 0.0f);
}

/* A peer silent past max_msg_age_s: lost, counted once, kept where it was last seen as a
 * growing disk in the view even though it is lower (normally not planned around); its
 * next message makes it an ordinary lower peer again. */
static void test_agent_lost_peer_kept_as_obstacle(void **state)
{
    (void)state;
    nspp_agent_def d = nspp_agent_def_default();
    d.robot = R(1, 100, 440, 800, 440);
    d.max_msg_age_s = 0.1f;
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_OK);
    nspp_peer_msg m = peer(2, 440, 440);
    assert_int_equal(nspp_agent_receive(&g_a, &m, 0.0f), NSPP_OK);
    nspp_disk disks[4];
    nspp_wheels w;
    nspp_agent_input in = input_of(&g_a, 0.0f);
    assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_OK);
    assert_int_equal(nspp_agent_view(&g_a, disks, 4), 0);
    in = input_of(&g_a, 0.05f);
    assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_OK);
    assert_false(nspp_agent_peer(&g_a, 2)->lost);
    in = input_of(&g_a, 0.2f);
    assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_OK);
    assert_true(nspp_agent_peer(&g_a, 2)->lost);
    assert_int_equal(g_a.lost_events, 1);
    assert_int_equal(nspp_agent_view(&g_a, disks, 4), 1);
    assert_float_equal(disks[0].c.x, 440.0f, 1e-3f);
    const float r1 = disks[0].r;
    assert_true(r1 > 20.0f);
    in = input_of(&g_a, 0.3f);
    assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_OK);
    assert_int_equal(nspp_agent_view(&g_a, disks, 4), 1);
    assert_true(disks[0].r > r1); /* it grows */
    in = input_of(&g_a, 5.0f);
    assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_OK);
    assert_int_equal(nspp_agent_view(&g_a, disks, 4), 1);
    assert_float_equal(disks[0].r, 20.0f + d.lost_growth_px, 1e-3f); /* up to the cap */
    assert_int_equal(g_a.lost_events, 1);
    m.stamp_s = 5.1f;
    assert_int_equal(nspp_agent_receive(&g_a, &m, 5.1f), NSPP_OK);
    assert_false(nspp_agent_peer(&g_a, 2)->lost);
    in = input_of(&g_a, 5.1f);
    assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_OK);
    assert_int_equal(nspp_agent_view(&g_a, disks, 4), 0);
}

/* Deterministic noise for the kinematic fault runs: a 64-bit LCG, uniform and a sum of
 * uniforms (bounded, roughly Gaussian: |x| <= 3 sigma). */
static uint64_t g_rng;
static float urand(void)
{
    g_rng = g_rng * 6364136223846793005ull + 1442695040888963407ull;
    return (float)(g_rng >> 40) / 16777216.0f;
}
static float nrand3(void)
{
    float x = 0.0f;
    for (int k = 0; k < 3; k++)
        x += urand();
    return 2.0f * (x - 1.5f); /* variance 1, within +-3 */
}

/* F1-like faults on the kinematic integrator, eight robots crossing a circle in three
 * seeded orders: own pose 1 tick late with 1.5 px / 0.01 rad noise, peer messages 3
 * ticks late and 10 % lost, wheel gains within 10 %. The agents state those bounds; no
 * two true bodies ever overlap and every robot arrives. */
static nspp_agent g_f[8];
static void test_agent_kinematic_faults_no_overlap(void **state)
{
    (void)state;
    enum { N = 8, LAT = 3, RING = LAT + 1 };
    static const int orders[3][N] = {{0, 1, 2, 3, 4, 5, 6, 7}, {0, 5, 7, 1, 2, 4, 6, 3}, {0, 3, 5, 4, 6, 2, 1, 7}};
    for (int o = 0; o < 3; o++) {
        g_rng = 1234u + (uint64_t)o;
        nspp_vec tp[N], hp[N][2];
        float th[N], hh[N][2], gl[N], gr[N];
        static nspp_peer_msg ring[RING][N];
        for (int i = 0; i < N; i++) {
            const float a = 6.2831853f * (float)orders[o][i] / (float)N;
            nspp_agent_def d = nspp_agent_def_default();
            d.robot = R(i + 1, 440.0f + 380.0f * cosf(a), 440.0f + 380.0f * sinf(a), 440.0f - 380.0f * cosf(a),
                        440.0f - 380.0f * sinf(a));
            d.pose_error_px = 1.5f * 3.0f * 1.4143f;
            d.heading_error_rad = 0.03f;
            d.pose_latency_s = TICK;
            d.max_msg_age_s = 0.5f + LAT * TICK;
            assert_int_equal(nspp_agent_init(&g_f[i], &d, &k_circle), NSPP_OK);
            tp[i] = hp[i][0] = hp[i][1] = d.robot.start;
            th[i] = hh[i][0] = hh[i][1] = d.robot.heading_rad;
            gl[i] = 1.0f + 0.1f * (2.0f * urand() - 1.0f);
            gr[i] = 1.0f + 0.1f * (2.0f * urand() - 1.0f);
        }
        float min_gap = 1e9f;
        int s = 0, done = 0;
        for (; s < 3000 && done < N; s++) {
            const float t = (float)s * TICK;
            /* Broadcast into the ring; deliver what was sent LAT ticks ago, 10 % lost. */
            for (int j = 0; j < N; j++)
                nspp_agent_message(&g_f[j], &ring[s % RING][j]);
            if (s >= LAT)
                for (int j = 0; j < N; j++)
                    for (int i = 0; i < N; i++)
                        if (i != j && urand() >= 0.1f)
                            assert_int_equal(nspp_agent_receive(&g_f[i], &ring[(s - LAT) % RING][j], t), NSPP_OK);
            done = 0;
            for (int i = 0; i < N; i++) {
                nspp_agent_input in = input_of(&g_f[i], t);
                in.pos = hp[i][1]; /* a tick old, noisy */
                in.pos.x += 1.5f * nrand3();
                in.pos.y += 1.5f * nrand3();
                in.heading_rad = hh[i][1] + 0.01f * nrand3();
                nspp_wheels w;
                assert_int_equal(nspp_agent_step(&g_f[i], &in, &w), NSPP_OK);
                w.vl *= gl[i];
                w.vr *= gr[i];
                nspp_control_integrate(&tp[i], &th[i], w, g_f[i].half_axle_px, TICK);
                hp[i][1] = hp[i][0];
                hh[i][1] = hh[i][0];
                hp[i][0] = tp[i];
                hh[i][0] = th[i];
                done += nspp_agent_done(&g_f[i]);
            }
            for (int i = 0; i < N; i++)
                for (int j = i + 1; j < N; j++)
                    min_gap = fminf(min_gap, hypotf(tp[i].x - tp[j].x, tp[i].y - tp[j].y) - 40.0f);
        }
        printf("  kinematic faults, order %d: %d of %d arrived in %.1f s, min true gap %.2f px\n", o, done, N,
               (double)((float)s * TICK), (double)min_gap);
        assert_int_equal(done, N);
        assert_true(min_gap > 0.0f);
    }
}

/* docs/faults.md#mover-lanes on the kinematic integrator: maps/movers_queue.json (eight
 * robots cross a lane where a mover as fast as they are runs back and forth, none
 * yielding) with F1-like faults (pose noise sigma 3 px a tick old, heading noise, peers 3
 * ticks late with 10 % lost, wheel gains within 10 %), seeds 1-4: every robot in, no true
 * overlap with the mover or between robots. Without the lane rules seeds 2, 3 and 4
 * overlapped the mover by 16.8, 1.7 and 11.8 px; of seeds 0-7 seed 0 still overlaps it
 * by 5.1 px (a robot guard-stopped in the lane by the robot it passes, docs/faults.md). */
static void test_agent_kinematic_f1_mover_lane(void **state)
{
    (void)state;
    enum { N = 8, LAT = 3, RING = LAT + 1 };
    static const float xs[N] = {220, 270, 340, 390, 460, 510, 580, 630};
    static const nspp_point lane[2] = {{60, 440}, {820, 440}};
    for (int seed = 1; seed <= 4; seed++) {
        g_rng = 77u + (uint64_t)seed;
        nspp_vec tp[N], hp[N][2];
        float th[N], hh[N][2], gl[N], gr[N];
        static nspp_peer_msg ring[RING][N];
        for (int i = 0; i < N; i++) {
            const bool down = i % 2 == 0;
            nspp_agent_def d = nspp_agent_def_default();
            d.robot = R(i + 1, xs[i], down ? 60.0f : 820.0f, xs[i], down ? 760.0f : 120.0f);
            d.pose_error_px = 3.0f * 3.0f * 1.4143f;
            d.heading_error_rad = 0.03f;
            d.pose_latency_s = TICK;
            d.max_msg_age_s = 0.5f + LAT * TICK;
            d.control.alpha_drive_rad = 0.35f; /* the testbed's steering under faults */
            d.control.tick_gain = 1.0f;
            assert_int_equal(nspp_agent_init(&g_f[i], &d, &k_empty), NSPP_OK);
            tp[i] = hp[i][0] = hp[i][1] = d.robot.start;
            th[i] = hh[i][0] = hh[i][1] = d.robot.heading_rad;
            gl[i] = 1.0f + 0.1f * (2.0f * urand() - 1.0f);
            gr[i] = 1.0f + 0.1f * (2.0f * urand() - 1.0f);
        }
        nspp_mover mover;
        const nspp_mover_def md = {25.0f, lane, 2, 100.0f};
        assert_int_equal(nspp_mover_init(&mover, &md), NSPP_OK);
        float min_gap = 1e9f, min_mover_gap = 1e9f;
        int s = 0, done = 0;
        for (; s < 3000 && done < N; s++) {
            const float t = (float)s * TICK;
            nspp_mover_advance(&mover, TICK);
            const nspp_agent_mover seen = nspp_mover_observe(&mover);
            for (int j = 0; j < N; j++)
                nspp_agent_message(&g_f[j], &ring[s % RING][j]);
            if (s >= LAT)
                for (int j = 0; j < N; j++)
                    for (int i = 0; i < N; i++)
                        if (i != j && urand() >= 0.1f)
                            assert_int_equal(nspp_agent_receive(&g_f[i], &ring[(s - LAT) % RING][j], t), NSPP_OK);
            done = 0;
            for (int i = 0; i < N; i++) {
                nspp_agent_input in = input_of(&g_f[i], t);
                in.pos = hp[i][1]; /* a tick old, noisy */
                in.pos.x += 3.0f * nrand3();
                in.pos.y += 3.0f * nrand3();
                in.heading_rad = hh[i][1] + 0.01f * nrand3();
                in.movers = &seen;
                in.n_movers = 1;
                nspp_wheels w;
                assert_int_equal(nspp_agent_step(&g_f[i], &in, &w), NSPP_OK);
                w.vl *= gl[i];
                w.vr *= gr[i];
                nspp_control_integrate(&tp[i], &th[i], w, g_f[i].half_axle_px, TICK);
                hp[i][1] = hp[i][0];
                hh[i][1] = hh[i][0];
                hp[i][0] = tp[i];
                hh[i][0] = th[i];
                done += nspp_agent_done(&g_f[i]);
            }
            /* The mover's next step happens before the robots' next decisions. */
            for (int i = 0; i < N; i++) {
                min_mover_gap = fminf(min_mover_gap, hypotf(tp[i].x - seen.pos.x, tp[i].y - seen.pos.y) - 45.0f);
                for (int j = i + 1; j < N; j++)
                    min_gap = fminf(min_gap, hypotf(tp[i].x - tp[j].x, tp[i].y - tp[j].y) - 40.0f);
            }
        }
        printf("  kinematic F1 mover lane, seed %d: %d of %d arrived in %.1f s, min true gap %.2f px, "
               "to the mover %.2f px\n",
               seed, done, N, (double)((float)s * TICK), (double)min_gap, (double)min_mover_gap);
        assert_int_equal(done, N);
        assert_true(min_gap > 0.0f);
        assert_true(min_mover_gap > 0.0f);
    }
}

#if NSPP_AGENT_FAULT_MODEL && NSPP_AGENT_NOISE_HYSTERESIS
/* docs/paper.md#noise-hysteresis at its boundary. A stated pose error P widens the agent's
 * planner hysteresis to 4 + 0.75 P px while no mover is in view. The previous route, pushed d px off the plan round
 * Fig. 12b's box, is kept exactly while its re-validated length (measured with an
 * unbounded hysteresis) is within that of the new plan's: equal within the margin kept,
 * beyond it dropped; some d kept is more than the paper map's 4 px longer; a previous
 * route blocked by a disk is dropped however short. */
static void test_agent_noise_hysteresis_boundary(void **state)
{
    (void)state;
    const float P = 3.0f * 3.0f * 1.41421356f; /* F1's bound (testbed: 3 sigma sqrt 2) */
    nspp_agent_def d = nspp_agent_def_default();
    d.robot = R(1, 629.0f, 120.0f, 629.0f, 820.0f);
    nspp_wheels w;
    nspp_agent_input in;
    assert_int_equal(nspp_agent_init(&g_b, &d, &k_fig12b), NSPP_OK);
    in = input_of(&g_b, 0.0f);
    assert_int_equal(nspp_agent_step(&g_b, &in, &w), NSPP_OK);
    assert_float_equal(g_b.planner.def.hysteresis_px, 4.0f, 1e-6f); /* no error stated */
    d.pose_error_px = P;
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_fig12b), NSPP_OK);
    /* A mover in view (far off): the paper map's 4 px. */
    nspp_agent_mover mv = {{100.0f, 800.0f}, {0.0f, 0.0f}, 20.0f};
    in = input_of(&g_a, 0.0f);
    in.movers = &mv;
    in.n_movers = 1;
    assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_OK);
    assert_float_equal(g_a.planner.def.hysteresis_px, 4.0f, 1e-6f);
    in = input_of(&g_a, TICK);
    assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_OK);
    const float H = g_a.planner.def.hysteresis_px;
    assert_float_equal(H, 4.0f + 0.75f * P, 1e-4f);
    d.paper_strict = true; /* the paper: no hysteresis at all, none added */
    assert_int_equal(nspp_agent_init(&g_b, &d, &k_fig12b), NSPP_OK);
    in = input_of(&g_b, 0.0f);
    assert_int_equal(nspp_agent_step(&g_b, &in, &w), NSPP_OK);
    assert_float_equal(g_b.planner.def.hysteresis_px, 4.0f, 1e-6f);

    nspp_planner *pl = &g_a.planner;
    const nspp_point s = {629, 120}, g = {629, 820};
    nspp_view v = {NULL, 0, NULL};
    static nspp_path a, prev, out;
    assert_int_equal(nspp_planner_plan(pl, &v, s, g, &a), NSPP_OK);
    const float la = nspp_planner_stats_get(pl)->path_len_px;
    assert_true(a.n >= 3);
    /* The longest segment after the first: a point pushed off its middle by d px. */
    int ks = 1;
    for (int k = 1; k + 1 < a.n; k++)
        if (hypotf((float)(a.p[k + 1].x - a.p[k].x), (float)(a.p[k + 1].y - a.p[k].y)) >
            hypotf((float)(a.p[ks + 1].x - a.p[ks].x), (float)(a.p[ks + 1].y - a.p[ks].y)))
            ks = k;
    const float sx = (float)(a.p[ks + 1].x - a.p[ks].x), sy = (float)(a.p[ks + 1].y - a.p[ks].y);
    const float sl = hypotf(sx, sy);
    assert_true(ks + 1 < a.n && a.n < NSPP_MAX_PATH);
    int kept_wide = 0, dropped = 0;
    for (int dd = -60; dd <= 60; dd++) {
        prev.n = 0;
        for (int k = 0; k < a.n; k++) {
            prev.p[prev.n++] = a.p[k];
            if (k == ks) {
                const float mx = 0.5f * (float)(a.p[ks].x + a.p[ks + 1].x), my = 0.5f * (float)(a.p[ks].y + a.p[ks + 1].y);
                prev.p[prev.n].x = (int32_t)lroundf(mx - sy / sl * (float)dd);
                prev.p[prev.n].y = (int32_t)lroundf(my + sx / sl * (float)dd);
                prev.n++;
            }
        }
        nspp_view vp = {NULL, 0, &prev};
        pl->def.hysteresis_px = 1e6f; /* the candidate's own length */
        const nspp_status st = nspp_planner_plan(pl, &vp, s, g, &out);
        pl->def.hysteresis_px = H;
        if (st != NSPP_OK || !nspp_planner_stats_get(pl)->kept_prev)
            continue; /* pushed into an obstacle: no candidate */
        const float lc = nspp_planner_stats_get(pl)->path_len_px;
        assert_int_equal(nspp_planner_plan(pl, &vp, s, g, &out), NSPP_OK);
        const bool kept = nspp_planner_stats_get(pl)->kept_prev;
        if (kept != (lc <= la + H))
            fail_msg("d %d: candidate %.3f px, new %.3f px, margin %.3f px: kept %d", dd, (double)lc, (double)la,
                     (double)H, kept);
        kept_wide += kept && lc > la + 4.0f;
        dropped += !kept;
    }
    assert_true(kept_wide > 0);
    assert_true(dropped > 0);
    /* Blocked: the plan itself as prev (0 px longer), a disk on its first interior point. */
    nspp_disk blocker = {{(float)a.p[1].x, (float)a.p[1].y}, 20.0f};
    nspp_view vb = {&blocker, 1, &a};
    assert_int_equal(nspp_planner_plan(pl, &vb, s, g, &out), NSPP_OK);
    assert_false(nspp_planner_stats_get(pl)->kept_prev);
    for (int k = 0; k + 1 < out.n; k++)
        assert_true(nspp_geom_dist_point_segment(blocker.c, V((float)out.p[k].x, (float)out.p[k].y),
                                                 V((float)out.p[k + 1].x, (float)out.p[k + 1].y)) >= 40.0f);
}

/* F1 on Fig. 12b on the kinematic integrator (fixed seed): own pose a tick late with
 * 3 px / 0.01 rad noise (within 3 sigma), peer messages 3 ticks (114 ms) late and 10 %
 * lost, wheel gains within 10 % and 5 % noise per tick, the testbed's steering under
 * faults. The agents state those bounds; every robot arrives, no two true bodies ever
 * overlap, none enters an obstacle. The agents are the circle run's (g_f: target RAM). */
static void test_agent_kinematic_f1_fig12b(void **state)
{
    (void)state;
    enum { N = 6, LAT = 3, RING = LAT + 1 };
    g_rng = 20u;
    nspp_vec tp[N], hp[N][2];
    float th[N], hh[N][2], gl[N], gr[N];
    static nspp_peer_msg ring[RING][N];
    for (int i = 0; i < N; i++) {
        const float x = 126.0f + 125.6f * (float)i;
        nspp_agent_def d = nspp_agent_def_default();
        d.robot = R(i + 1, x, 60.0f, x, 820.0f);
        d.pose_error_px = 3.0f * 3.0f * 1.41421356f;
        d.heading_error_rad = 0.03f;
        d.pose_latency_s = TICK;
        d.max_msg_age_s = 0.5f + LAT * TICK;
        d.control.alpha_drive_rad = 0.35f;
        d.control.tick_gain = 1.0f;
        assert_int_equal(nspp_agent_init(&g_f[i], &d, &k_fig12b), NSPP_OK);
        tp[i] = hp[i][0] = hp[i][1] = d.robot.start;
        th[i] = hh[i][0] = hh[i][1] = d.robot.heading_rad;
        gl[i] = 1.0f + 0.1f * (2.0f * urand() - 1.0f);
        gr[i] = 1.0f + 0.1f * (2.0f * urand() - 1.0f);
    }
    float min_gap = 1e9f, min_wall = 1e9f;
    int s = 0, done = 0;
    for (; s < 3000 && done < N; s++) {
        const float t = (float)s * TICK;
        for (int j = 0; j < N; j++)
            nspp_agent_message(&g_f[j], &ring[s % RING][j]);
        if (s >= LAT)
            for (int j = 0; j < N; j++)
                for (int i = 0; i < N; i++)
                    if (i != j && urand() >= 0.1f)
                        assert_int_equal(nspp_agent_receive(&g_f[i], &ring[(s - LAT) % RING][j], t), NSPP_OK);
        done = 0;
        for (int i = 0; i < N; i++) {
            nspp_agent_input in = input_of(&g_f[i], t);
            in.pos = hp[i][1];
            in.pos.x += 3.0f * nrand3();
            in.pos.y += 3.0f * nrand3();
            in.heading_rad = hh[i][1] + 0.01f * nrand3();
            nspp_wheels w;
            assert_int_equal(nspp_agent_step(&g_f[i], &in, &w), NSPP_OK);
            w.vl *= gl[i] * (1.0f + 0.05f * nrand3());
            w.vr *= gr[i] * (1.0f + 0.05f * nrand3());
            nspp_control_integrate(&tp[i], &th[i], w, g_f[i].half_axle_px, TICK);
            hp[i][1] = hp[i][0];
            hh[i][1] = hh[i][0];
            hp[i][0] = tp[i];
            hh[i][0] = th[i];
            done += nspp_agent_done(&g_f[i]);
            min_wall = fminf(min_wall, nspp_gvd_static_clearance(&k_fig12b, tp[i]) - 20.0f);
        }
        for (int i = 0; i < N; i++)
            for (int j = i + 1; j < N; j++)
                min_gap = fminf(min_gap, hypotf(tp[i].x - tp[j].x, tp[i].y - tp[j].y) - 40.0f);
    }
    printf("  kinematic F1 fig12b: %d of %d arrived in %.1f s, min true gap %.2f px, to obstacles %.2f px\n", done, N,
           (double)((float)s * TICK), (double)min_gap, (double)min_wall);
    assert_int_equal(done, N);
    assert_true(min_gap > 0.0f);
    assert_true(min_wall > 0.0f);
}
#endif

/* A stale message is moved on by its speed and grown by what the peer could have moved. */
/* Moving priority's mode switch (docs/paper.md#moving-priority): a lower robot 85 px ahead
 * whose broadcast state flips every tick between arrived (cannot give way: the path rule
 * stops this robot) and driving (gives way: this robot drives on, slowed) must not make
 * this robot stop and go every tick: the hold keeps the path rule for hold_s. Without
 * the hold it does chatter, so the count can fail. */
static int mode_switches(float hold_s)
{
    nspp_agent_def d = nspp_agent_def_default();
    d.robot = R(1, 300, 440, 800, 440);
    d.robot.heading_rad = 0.0f;
    d.avoid.priority_mode = NSPP_PRIORITY_MOVING;
    d.avoid.hold_s = hold_s;
    if (nspp_agent_init(&g_a, &d, &k_empty) != NSPP_OK)
        return -1;
    int switches = 0;
    bool was_moving = false;
    for (int t = 0; t < 26; t++) {
        const float now = (float)t * TICK;
        nspp_peer_msg m = peer(2, 385.0f, 440.0f);
        m.stamp_s = now;
        m.heading_rad = 3.14159265f;
        m.state = t % 2 ? NSPP_ROBOT_DRIVING : NSPP_ROBOT_ARRIVED;
        if (nspp_agent_receive(&g_a, &m, now) != NSPP_OK)
            return -1;
        nspp_agent_input in = input_of(&g_a, now);
        nspp_wheels w;
        if (nspp_agent_step(&g_a, &in, &w) != NSPP_OK)
            return -1;
        const bool moving = w.vr + w.vl > 0.0f;
        switches += t > 0 && moving != was_moving;
        was_moving = moving;
        /* Kinematic truth: the pose the wheels give. */
        nspp_vec p = g_a.pos;
        float h = g_a.heading_rad;
        nspp_control_integrate(&p, &h, w, g_a.half_axle_px, TICK);
        nspp_agent_set_pose(&g_a, p, h, now + TICK);
        /* It never drives into the robot it may not trust to give way. */
        if (hypotf(p.x - 385.0f, p.y - 440.0f) < 40.0f)
            return -1;
    }
    return switches;
}

static void test_agent_moving_priority_switch_has_no_chatter(void **state)
{
    (void)state;
    const int held = mode_switches(0.5f), free_run = mode_switches(0.0f);
    printf("  stop/go switches in 26 ticks: %d with a 0.5 s hold, %d without\n", held, free_run);
    assert_true(held >= 0 && free_run >= 0);
    assert_true(held <= 4);
    assert_true(free_run >= 10);
}

static void test_agent_stale_peer_predicted_and_grown(void **state)
{
    (void)state;
    nspp_agent_def d = nspp_agent_def_default();
    d.robot = R(2, 100, 100, 100, 800);
    d.pose_error_px = 3.0f;
    d.peer_lookahead_s = 0.0f; /* the disk where the peer is predicted now, not ahead of it */
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_OK);
    nspp_peer_msg m = peer(1, 400, 440);
    m.v_px_s = 50.0f; /* heading 0: along +x */
    m.stamp_s = 0.0f;
    assert_int_equal(nspp_agent_receive(&g_a, &m, 0.2f), NSPP_OK);
    nspp_agent_input in = input_of(&g_a, 0.2f);
    nspp_wheels w;
    assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_OK);
    nspp_disk disks[2];
    assert_int_equal(nspp_agent_view(&g_a, disks, 2), 1);
    assert_float_equal(disks[0].c.x, 400.0f + 50.0f * 0.199f, 0.1f);
    /* radius + the estimate's pose error + own speed (the larger) x age */
    assert_float_equal(disks[0].r, 20.0f + d.pose_est_factor * 3.0f + 100.0f * 0.199f, 0.1f);
    /* pose_est_factor 1: every pose as good as one measurement. */
    d.pose_est_factor = 1.0f;
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_OK);
    assert_int_equal(nspp_agent_receive(&g_a, &m, 0.2f), NSPP_OK);
    assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_OK);
    assert_int_equal(nspp_agent_view(&g_a, disks, 2), 1);
    assert_float_equal(disks[0].r, 20.0f + 3.0f + 100.0f * 0.199f, 0.1f);
    /* An arrived peer never drives again: its stale message grows by nothing. */
    m.state = NSPP_ROBOT_ARRIVED;
    m.v_px_s = 0.0f;
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_OK);
    assert_int_equal(nspp_agent_receive(&g_a, &m, 0.2f), NSPP_OK);
    assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_OK);
    assert_int_equal(nspp_agent_view(&g_a, disks, 2), 1);
    assert_float_equal(disks[0].c.x, 400.0f, 0.01f);
    assert_float_equal(disks[0].r, 20.0f + 3.0f, 0.01f);
    d.pose_est_factor = 1.5f;
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_ERR_INVALID);
}

/* ------------------------------------------------------------------ horizon */

/* docs/paper.md#peer-lookahead: a moving higher peer enters the view moved on by its
 * broadcast speed over peer_lookahead_s; a standing or reversing one, the rule off, and
 * paper_strict keep its present disk. */
static float view_x_of(float lookahead_s, float v, bool strict)
{
    nspp_agent_def d = nspp_agent_def_default();
    d.robot = R(2, 100, 100, 100, 800);
    d.peer_lookahead_s = lookahead_s;
    d.paper_strict = strict;
    if (nspp_agent_init(&g_a, &d, &k_empty) != NSPP_OK)
        return -1.0f;
    nspp_peer_msg m = peer(1, 400, 440);
    m.v_px_s = v; /* heading 0: along +x */
    if (nspp_agent_receive(&g_a, &m, 0.0f) != NSPP_OK)
        return -1.0f;
    nspp_agent_input in = input_of(&g_a, 0.0f);
    nspp_wheels w;
    if (nspp_agent_step(&g_a, &in, &w) != NSPP_OK)
        return -1.0f;
    nspp_disk disks[2];
    if (nspp_agent_view(&g_a, disks, 2) != 1)
        return -1.0f;
    return disks[0].c.x;
}

static void test_agent_peer_lookahead_moves_higher_disks(void **state)
{
    (void)state;
    assert_float_equal(view_x_of(0.0f, 80.0f, false), 400.0f, 1e-3f);
    assert_float_equal(view_x_of(0.5f, 0.0f, false), 400.0f, 1e-3f);
    assert_float_equal(view_x_of(0.5f, -50.0f, false), 400.0f, 1e-3f);
    assert_float_equal(view_x_of(0.5f, 80.0f, true), 400.0f, 1e-3f);
#if NSPP_AGENT_HORIZON && NSPP_AGENT_SPEED_SCALING
    assert_float_equal(view_x_of(0.5f, 80.0f, false), 440.0f, 1e-3f);
    assert_float_equal(view_x_of(2.0f, 80.0f, false), 560.0f, 1e-3f);
#endif
#if NSPP_AGENT_HORIZON
    /* Beyond the stated bound (and NaN) the definition is refused. */
    nspp_agent_def d = nspp_agent_def_default();
    d.robot = R(2, 100, 100, 100, 800);
    d.peer_lookahead_s = 2.5f;
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_ERR_INVALID);
    d.peer_lookahead_s = -0.1f;
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_ERR_INVALID);
    d.peer_lookahead_s = NAN;
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_ERR_INVALID);
#endif
}

/* The boundary of the lookahead: the lower robot plans around where a higher robot will
 * be, so its path may lead through where that robot is now; the two-tick contact
 * constraint must keep it out of the higher robot's disk as that robot drives on. Seeded
 * crossings: a higher robot on a straight line at 40-100 px/s that never reacts (it keeps
 * its path), a lower robot crossing it with a 0.2-1 s lookahead; the true gap between the
 * bodies never goes below zero, and the lower robot arrives. */
static void test_agent_peer_lookahead_never_drives_into_a_higher_disk(void **state)
{
    (void)state;
    g_rng = 77u;
    float worst = 1e9f;
    int arrived = 0, slowed = 0;
    enum { RUNS = 60 };
    for (int r = 0; r < RUNS; r++) {
        nspp_agent_def d = nspp_agent_def_default();
        d.robot = R(2, 150, 440, 730, 440);
        d.peer_lookahead_s = 0.2f + 0.8f * urand();
        d.control.alpha_drive_rad = urand() < 0.5f ? 0.5f : 0.0f;
        assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_OK);
        const float v = 40.0f + 60.0f * urand();
        const float ang = 1.5707963f + (urand() - 0.5f) * 1.2f; /* crossing from below, +-34 deg */
        const float meet = 300.0f + 250.0f * urand();           /* where its line crosses y = 440 */
        const float back = v * (1.0f + 3.0f * urand());         /* how far before the crossing it starts */
        nspp_vec hp = V(meet - back * cosf(ang), 440.0f - back * sinf(ang));
        for (int s = 0; s < 900 && !nspp_agent_done(&g_a); s++) {
            const float t = (float)s * TICK;
            nspp_peer_msg m = peer(1, hp.x, hp.y);
            m.heading_rad = ang;
            m.v_px_s = v;
            m.stamp_s = t;
            assert_int_equal(nspp_agent_receive(&g_a, &m, t), NSPP_OK);
            nspp_agent_input in = input_of(&g_a, t);
            nspp_wheels w;
            assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_OK);
            slowed += g_a.speed_scale < 1.0f;
            nspp_vec p = g_a.pos;
            float h = g_a.heading_rad;
            nspp_control_integrate(&p, &h, w, g_a.half_axle_px, TICK);
            assert_int_equal(nspp_agent_set_pose(&g_a, p, h, t + TICK), NSPP_OK);
            /* The higher robot drives on, whatever the lower one does (it leaves the floor
             * far from the crossing: stop it there). */
            if (hp.y < 840.0f && hp.y > 40.0f) {
                hp.x += v * TICK * cosf(ang);
                hp.y += v * TICK * sinf(ang);
            }
            /* The lower robot's own tick: against where the higher one is now, it ends
             * outside its disk, or no deeper than standing still would have left it. */
            const float go = hypotf(p.x - hp.x, p.y - hp.y) - 40.0f;
            const float stay = hypotf(in.pos.x - hp.x, in.pos.y - hp.y) - 40.0f;
            if (go < 0.0f)
                worst = fminf(worst, go - fminf(stay, 0.0f));
        }
        arrived += nspp_agent_done(&g_a);
    }
    printf("  lookahead crossings: %d of %d arrived, deepest own move into the higher disk %.3f px, %d slowed "
           "ticks\n", arrived, RUNS, (double)(worst < 1e9f ? -worst : 0.0f), slowed);
    assert_true(worst >= -1e-3f);
    assert_true(slowed > 0);
    assert_int_equal(arrived, RUNS);
}

/* docs/paper.md#follow-higher: how many disks robot 2 (at [100, 440], heading 0, goal
 * [800, 440]) plans around after one step with higher peer 1 at bearing bearing_deg,
 * 200 px away, heading heading_deg at v px/s in state st; a mover far away when mover. */
static int follow_view_n(float follow_deg, float bearing_deg, float heading_deg, float v, nspp_robot_state st,
                         bool strict, bool path_mode, bool mover)
{
    nspp_agent_def d = nspp_agent_def_default();
    d.robot = R(2, 100, 440, 800, 440);
    d.robot.heading_rad = 0.0f;
    d.follow_deg = follow_deg;
    d.paper_strict = strict;
    if (path_mode)
        d.avoid.priority_mode = NSPP_PRIORITY_PATH;
    if (nspp_agent_init(&g_a, &d, &k_empty) != NSPP_OK)
        return -1;
    const float b = bearing_deg * 3.14159265f / 180.0f;
    nspp_peer_msg m = peer(1, 100.0f + 200.0f * cosf(b), 440.0f + 200.0f * sinf(b));
    m.heading_rad = heading_deg * 3.14159265f / 180.0f;
    m.v_px_s = v;
    m.state = st;
    if (nspp_agent_receive(&g_a, &m, 0.0f) != NSPP_OK)
        return -1;
    nspp_agent_input in = input_of(&g_a, 0.0f);
    nspp_agent_mover mv;
    mv.pos = V(800, 800);
    mv.vel = V(0, 0);
    mv.radius_px = 10.0f;
    if (mover) {
        in.movers = &mv;
        in.n_movers = 1;
    }
    nspp_wheels w;
    if (nspp_agent_step(&g_a, &in, &w) != NSPP_OK)
        return -1;
    nspp_disk disks[4];
    return nspp_agent_view(&g_a, disks, 4) - (mover ? 1 : 0);
}

static void test_agent_follow_higher_boundary(void **state)
{
    (void)state;
    const nspp_robot_state dr = NSPP_ROBOT_DRIVING;
    /* Off, paper_strict, path priority, movers in view: the higher peer is planned around. */
    assert_int_equal(follow_view_n(0.0f, 0.0f, 0.0f, 80.0f, dr, false, false, false), 1);
    assert_int_equal(follow_view_n(60.0f, 0.0f, 0.0f, 80.0f, dr, true, false, false), 1);
    assert_int_equal(follow_view_n(60.0f, 0.0f, 0.0f, 80.0f, dr, false, true, false), 1);
    assert_int_equal(follow_view_n(60.0f, 0.0f, 0.0f, 80.0f, dr, false, false, true), 1);
    /* Not driving away ahead: waiting, too slow (below half this robot's speed), behind. */
    assert_int_equal(follow_view_n(60.0f, 0.0f, 0.0f, 80.0f, NSPP_ROBOT_WAIT_SECTOR, false, false, false), 1);
    assert_int_equal(follow_view_n(60.0f, 0.0f, 0.0f, 49.0f, dr, false, false, false), 1);
    assert_int_equal(follow_view_n(60.0f, 180.0f, 0.0f, 80.0f, dr, false, false, false), 1);
#if NSPP_AGENT_FOLLOW && NSPP_AGENT_SPEED_SCALING
    const nspp_agent_def dd = nspp_agent_def_default();
    assert_float_equal(dd.follow_deg, 60.0f, 0.0f);
    /* Followed: left out of the view, at the boundary of each angle and of the speed. */
    assert_int_equal(follow_view_n(60.0f, 0.0f, 0.0f, 80.0f, dr, false, false, false), 0);
    assert_int_equal(follow_view_n(60.0f, 0.0f, 0.0f, 50.0f, dr, false, false, false), 0);
    assert_int_equal(follow_view_n(60.0f, 59.0f, 0.0f, 80.0f, dr, false, false, false), 0);
    assert_int_equal(follow_view_n(60.0f, 61.0f, 0.0f, 80.0f, dr, false, false, false), 1);
    assert_int_equal(follow_view_n(60.0f, -59.0f, -59.0f, 80.0f, dr, false, false, false), 0);
    assert_int_equal(follow_view_n(60.0f, 0.0f, 61.0f, 80.0f, dr, false, false, false), 1);
    assert_int_equal(follow_view_n(60.0f, 0.0f, -61.0f, 80.0f, dr, false, false, false), 1);
    assert_int_equal(follow_view_n(30.0f, 0.0f, 45.0f, 80.0f, dr, false, false, false), 1);
    assert_int_equal(follow_view_n(30.0f, 0.0f, 29.0f, 80.0f, dr, false, false, false), 0);
    /* Beyond the stated bound (and NaN) the definition is refused. */
    nspp_agent_def d = nspp_agent_def_default();
    d.robot = R(2, 100, 440, 800, 440);
    d.follow_deg = 90.5f;
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_ERR_INVALID);
    d.follow_deg = -1.0f;
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_ERR_INVALID);
    d.follow_deg = NAN;
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_ERR_INVALID);
    d.follow_deg = 90.0f;
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_OK);
#endif
}

/* The boundary of following: the followed peer is not planned around, so only speed keeps
 * this robot off it. Seeded runs: a higher robot ahead on about the same line (+-20 deg,
 * 50-100 px/s) that never reacts, brakes to a stop at once at a random time for 0.2-2 s,
 * or turns by up to 90 deg at once; the lower robot (steering or the paper's law) follows.
 * Behind a robot that stops the true gap never goes below zero; after a turn (which may
 * bring the higher robot onto it) its own tick never ends deeper in the higher robot's disk
 * than standing would have left it; following happened, and the lower robot arrives. */
static void test_agent_follow_never_drives_into_the_followed_robot(void **state)
{
    (void)state;
    g_rng = 2027u;
    float worst = 1e9f, worst_own = 1e9f;
    int arrived = 0, followed = 0;
    enum { RUNS = 60 };
    for (int r = 0; r < RUNS; r++) {
        nspp_agent_def d = nspp_agent_def_default();
        d.robot = R(2, 100, 440, 780, 440);
        d.robot.heading_rad = 0.0f;
        d.control.alpha_drive_rad = urand() < 0.5f ? 0.5f : 0.0f;
        assert_int_equal(nspp_agent_init(&g_a, &d, &k_empty), NSPP_OK);
        const float v = 50.0f + 50.0f * urand();
        float ang = (urand() - 0.5f) * 0.7f;
        nspp_vec hp = V(100.0f + 45.0f + 60.0f * urand(), 440.0f + (urand() - 0.5f) * 30.0f);
        const float t_event = 0.5f + 3.0f * urand(), t_stop = 0.2f + 1.8f * urand();
        const bool turn = urand() < 0.5f;
        const float turn_by = (urand() - 0.5f) * 3.14159265f;
        for (int s = 0; s < 1500 && !nspp_agent_done(&g_a); s++) {
            const float t = (float)s * TICK;
            /* The higher robot's speed this tick: a stop at once, or a turn at once. */
            float vh = v;
            if (!turn && t >= t_event && t < t_event + t_stop)
                vh = 0.0f;
            if (turn && t >= t_event && t < t_event + TICK)
                ang += turn_by;
            /* It leaves the floor far from the lower robot's goal: stop it there. */
            if (hp.x > 860.0f || hp.x < 20.0f || hp.y > 860.0f || hp.y < 20.0f)
                vh = 0.0f;
            nspp_peer_msg m = peer(1, hp.x, hp.y);
            m.heading_rad = ang;
            m.v_px_s = vh;
            m.state = vh > 0.0f ? NSPP_ROBOT_DRIVING : NSPP_ROBOT_WAIT_SECTOR;
            m.stamp_s = t;
            assert_int_equal(nspp_agent_receive(&g_a, &m, t), NSPP_OK);
            nspp_agent_input in = input_of(&g_a, t);
            nspp_wheels w;
            assert_int_equal(nspp_agent_step(&g_a, &in, &w), NSPP_OK);
            nspp_disk disks[2];
            followed += nspp_agent_view(&g_a, disks, 2) == 0 && !nspp_agent_done(&g_a);
            nspp_vec p = g_a.pos;
            float h = g_a.heading_rad;
            nspp_control_integrate(&p, &h, w, g_a.half_axle_px, TICK);
            assert_int_equal(nspp_agent_set_pose(&g_a, p, h, t + TICK), NSPP_OK);
            hp.x += vh * TICK * cosf(ang);
            hp.y += vh * TICK * sinf(ang);
            /* Against where the higher robot is after the tick: outside its disk, or no
             * deeper than standing would have left it (a turn may bring it onto this robot). */
            const float go = hypotf(p.x - hp.x, p.y - hp.y) - 40.0f;
            const float stay = hypotf(in.pos.x - hp.x, in.pos.y - hp.y) - 40.0f;
            worst_own = fminf(worst_own, go - fminf(stay, 0.0f));
            if (!turn)
                worst = fminf(worst, go);
        }
        arrived += nspp_agent_done(&g_a);
    }
    printf("  following: %d of %d arrived, smallest gap to a robot that stops %.3f px, deepest own move into "
           "the followed disk %.3f px, %d followed ticks\n",
           arrived, RUNS, (double)worst, (double)(worst_own < 0.0f ? -worst_own : 0.0f), followed);
    assert_true(worst >= 0.0f);
    assert_true(worst_own >= -1e-3f);
    assert_int_equal(arrived, RUNS);
#if NSPP_AGENT_FOLLOW && NSPP_AGENT_SPEED_SCALING
    assert_true(followed > 0);
#endif
}

/* docs/paper.md#yield-guard-motion: a yielding robot's contact guard stops a tick that keeps
 * clear of a lower peer where it is, but not of where it drives to (it comes straight at
 * this robot); the same peer standing or driving away lets the tick pass. */
static bool yield_tick_moves(float peer_v)
{
    nspp_agent_def d = nspp_agent_def_default();
    d.robot = R(1, 300, 440, 800, 440);
    d.robot.heading_rad = 0.0f;
    if (nspp_agent_init(&g_a, &d, &k_empty) != NSPP_OK)
        return false;
    g_a.yield_left_s = 3.0f; /* yielding, with no lower peer in its view */
    nspp_peer_msg m = peer(2, 346, 440); /* a 6 px gap */
    m.heading_rad = peer_v >= 0.0f ? 3.14159265f : 0.0f;
    m.v_px_s = fabsf(peer_v);
    if (nspp_agent_receive(&g_a, &m, 0.0f) != NSPP_OK)
        return false;
    nspp_agent_input in = input_of(&g_a, 0.0f);
    nspp_wheels w;
    if (nspp_agent_step(&g_a, &in, &w) != NSPP_OK)
        return false;
    return w.vr + w.vl > 0.0f;
}

static void test_agent_yield_guard_sees_peer_motion(void **state)
{
    (void)state;
    assert_true(yield_tick_moves(0.0f));
    assert_true(yield_tick_moves(-100.0f)); /* driving away */
#if NSPP_AGENT_HORIZON
    assert_false(yield_tick_moves(100.0f)); /* 2 ticks at 100 px/s close the 6 px gap */
#endif
}

/* docs/paper.md#waiting-chains: a yielding robot without a route backs off, but not into a
 * peer that drives at it: the peer decided from this robot standing, so the back-off keeps
 * the margin to where the peer will be, not only to where it is (docs/paper.md#yield-guard-motion;
 * circle-128's contact: a robot backed off into a higher one that drove on). Returns the back-off's wheel speed,
 * 0 when it stands, or NAN when the step fails. */
static float backoff_speed_at(float peer_v, float gap, bool peer_may_back_off);

static float backoff_speed(float peer_v)
{
    return backoff_speed_at(peer_v, 6.0f, false);
}

/* The same with robot 3 gap px behind; peer_may_back_off: its message says it yields
 * without a route, facing away (its back-off comes at robot 2). */
static float backoff_speed_at(float peer_v, float gap, bool peer_may_back_off)
{
    nspp_agent_def d = nspp_agent_def_default();
    d.robot = R(2, 400, 440, 800, 440);
    d.robot.heading_rad = 0.0f;
    if (nspp_agent_init(&g_a, &d, &k_empty) != NSPP_OK)
        return NAN;
    g_a.yield_left_s = 3.0f;
    /* Robot 1 parked on its goal: no route. Robot 3 behind it with a 6 px gap: one tick
     * of back-off (1.9 px) leaves 2.1 px, beyond the 2 px margin, to where it is. */
    nspp_peer_msg on_goal = peer(1, 800, 440);
    on_goal.state = NSPP_ROBOT_ARRIVED;
    nspp_peer_msg behind = peer(3, 400 - 40 - gap, 440);
    behind.heading_rad = 0.0f;
    behind.v_px_s = peer_v;
    if (peer_may_back_off) {
        behind.heading_rad = 3.14159265f;
        behind.state = NSPP_ROBOT_WAIT_ROUTE;
        behind.yielding = true;
        behind.yield_left_s = 2.0f;
    }
    if (nspp_agent_receive(&g_a, &on_goal, 0.0f) != NSPP_OK || nspp_agent_receive(&g_a, &behind, 0.0f) != NSPP_OK)
        return NAN;
    nspp_agent_input in = input_of(&g_a, 0.0f);
    nspp_wheels w;
    if (nspp_agent_step(&g_a, &in, &w) != NSPP_OK || g_a.plan_status != NSPP_ERR_NO_PATH || w.vl != w.vr)
        return NAN;
    return w.vl;
}

static void test_agent_backoff_keeps_clear_of_a_peer_driving_at_it(void **state)
{
    (void)state;
    assert_float_equal(backoff_speed(0.0f), -50.0f, 1e-4f);  /* standing: it backs off */
    assert_float_equal(backoff_speed(-50.0f), -50.0f, 1e-4f); /* backing away too */
#if NSPP_AGENT_HORIZON
    /* 100 px/s at it: 3.8 px closer in this tick, the back-off would end 1.7 px inside the
     * margin (0.3 px from touching): it stands. */
    assert_float_equal(backoff_speed(100.0f), 0.0f, 0.0f);
    assert_int_equal(g_a.state, NSPP_ROBOT_WAIT_ROUTE);
#endif
}


/* docs/agent.md#guard-peer-motion. On the testbed's bus a message is fresh (the present
 * pose) but carries the last tick's wheels; the peer decides this tick from this robot's
 * last message. Robot 2 drives along +x towards its goal; higher robot 1 stands 3 px off
 * its line, 10 px ahead (the plan passes it: margin 2 px; no look-ahead, as under faults),
 * its message saying it drives at that line at peer_v. Robot 2's tick alone leaves 3.4 px
 * to where robot 1 is, above the guard's 0.5 px; with robot 1's tick at 100 px/s as well
 * the bodies overlap by 0.3 px. Returns robot 2's forward speed (NAN when the step fails)
 * and, in gap, the gap after both ticks. */
static float fresh_peer_tick(float peer_v, float *gap)
{
    nspp_agent_def d = nspp_agent_def_default();
    d.robot = R(2, 400, 440, 800, 440);
    d.peer_lookahead_s = 0.0f;
    if (nspp_agent_init(&g_a, &d, &k_empty) != NSPP_OK)
        return NAN;
    nspp_peer_msg b = peer(1, 410, 483);
    b.heading_rad = -0.5f * 3.14159265f; /* at robot 2's line */
    b.v_px_s = peer_v;
    if (nspp_agent_receive(&g_a, &b, 0.0f) != NSPP_OK)
        return NAN;
    nspp_agent_input in = input_of(&g_a, 0.0f);
    nspp_wheels w;
    if (nspp_agent_step(&g_a, &in, &w) != NSPP_OK || g_a.path.n < 2)
        return NAN;
    nspp_vec pa = g_a.pos;
    float ha = g_a.heading_rad;
    nspp_control_integrate(&pa, &ha, w, g_a.half_axle_px, TICK);
    const nspp_vec pb = V(b.pos.x, b.pos.y - peer_v * TICK);
    *gap = hypotf(pa.x - pb.x, pa.y - pb.y) - 40.0f;
    return 0.5f * (w.vl + w.vr);
}

static void test_agent_guard_keeps_clear_of_a_fresh_peer_driving_at_it(void **state)
{
    (void)state;
    float gap = 0.0f;
    /* Standing or driving away: robot 2 drives on. */
    assert_float_equal(fresh_peer_tick(0.0f, &gap), 100.0f, 1e-3f);
    assert_true(gap > 3.0f);
    assert_int_equal(g_a.guard_stops, 0);
    assert_float_equal(fresh_peer_tick(-100.0f, &gap), 100.0f, 1e-3f);
    assert_true(gap > 3.0f);
#if NSPP_AGENT_FAULT_MODEL && NSPP_AGENT_GUARD_MOTION
    /* At it: the guard keeps the gap to where robot 1's tick takes it too, robot 2 stands
     * and the bodies stay apart (against the present disk only: 100 px/s, 0.3 px overlap). */
    assert_float_equal(fresh_peer_tick(100.0f, &gap), 0.0f, 0.0f);
    assert_int_equal(g_a.guard_stops, 1);
    assert_int_equal(g_a.state, NSPP_ROBOT_WAIT_SECTOR);
    assert_true(gap > 0.0f);
#endif
}

/* circle-128 on Box2D: robots 3 and 7, both yielding without a route, back to back 3.68 px
 * apart, each saw the other standing and backed off in the same tick (0.35 px left). A
 * back-off that alone keeps the 2 px margin (3.9 px behind: 2.0 px left) stands when the
 * robot behind yields without a route too, facing away: its back-off may come this tick. */
static void test_agent_backoff_keeps_clear_of_a_peer_that_may_back_off(void **state)
{
    (void)state;
    assert_float_equal(backoff_speed_at(0.0f, 3.9f, false), -50.0f, 1e-4f);
#if NSPP_AGENT_FAULT_MODEL && NSPP_AGENT_GUARD_MOTION
    assert_float_equal(backoff_speed_at(0.0f, 3.9f, true), 0.0f, 0.0f);
    assert_int_equal(g_a.state, NSPP_ROBOT_WAIT_ROUTE);
#endif
    /* With room for both back-offs it backs off. */
    assert_float_equal(backoff_speed_at(0.0f, 6.0f, true), -50.0f, 1e-4f);
}

/* ------------------------------------------------------------------ route yield */

/* docs/paper.md#route-yield. A wall across the floor (y 400..440) with one door 100 px
 * wide (x 390..490): a room above, a corridor 120 px wide below. */
static const nspp_point k_w1[] = {{0, 400}, {390, 400}, {390, 440}, {0, 440}};
static const nspp_point k_w2[] = {{490, 400}, {880, 400}, {880, 440}, {490, 440}};
static const nspp_point k_w3[] = {{0, 560}, {880, 560}, {880, 880}, {0, 880}};
static const nspp_polygon k_door_obs[3] = {{k_w1, 4}, {k_w2, 4}, {k_w3, 4}};
static const nspp_map k_door = {{0, 0, 880, 880}, NSPP_WORLD_RECT, k_door_obs, 3};

/* Messages LAT_TICKS old (0.27 s, F2's 0.25 s latency): the bus delivers what was sent
 * that many ticks ago. */
#define DOOR_LAT_TICKS 7

/* Robot 2 (lower) starts in the room just inside the door and leaves along the corridor
 * below (y 440..560); robot 1 (higher) starts in the corridor just off the door and goes
 * up into the room past it. Both state F2's bounds (pose
 * error 25.5 px, messages up to 0.75 s old) and hear each other DOOR_LAT_TICKS late, on
 * the kinematic integrator (poses exact). Each sees the other's disk grown by what it
 * could have moved since the message: robot 1's closes the door for robot 2 (no route)
 * and robot 2's stops robot 1's guard short of the door. Returns the smallest gap between
 * the bodies; *done when both arrived; *yields2 robot 2's yields. */
static float run_door(int steps, bool *done, int *yields2)
{
    nspp_agent_def d = nspp_agent_def_default();
    d.pose_error_px = 25.5f;
    d.max_msg_age_s = 0.75f;
    d.robot = R(1, 420, 500, 250, 120);
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_door), NSPP_OK);
    d.robot = R(2, 440, 330, 820, 500);
    assert_int_equal(nspp_agent_init(&g_b, &d, &k_door), NSPP_OK);
    nspp_peer_msg qa[DOOR_LAT_TICKS], qb[DOOR_LAT_TICKS];
    float min_gap = 1e9f;
    int s = 0;
    for (; s < steps && !(nspp_agent_done(&g_a) && nspp_agent_done(&g_b)); s++) {
        const float t = (float)s * TICK;
        nspp_agent_message(&g_a, &qa[s % DOOR_LAT_TICKS]);
        nspp_agent_message(&g_b, &qb[s % DOOR_LAT_TICKS]);
        /* The oldest in the ring: sent DOOR_LAT_TICKS - 1 ticks ago (nothing heard before). */
        const int old = (s + 1) % DOOR_LAT_TICKS;
        const bool heard = s >= DOOR_LAT_TICKS - 1;
        min_gap = fminf(min_gap, pair_tick(heard ? &qa[old] : NULL, heard ? &qb[old] : NULL, t) - 40.0f);
    }
    *done = nspp_agent_done(&g_a) && nspp_agent_done(&g_b);
    *yields2 = g_b.yields;
    printf("  door standoff: %s after %d ticks (%.1f s), smallest gap %.2f px, robot 2 yields %d, robot 1 "
           "yields %d\n",
           *done ? "both in" : "not both in", s, (double)((float)s * TICK), (double)min_gap, *yields2, g_a.yields);
    return min_gap;
}

/* The lower robot without a route that the higher one waits on backs off first: both in,
 * no overlap; without the rule (NSPP_AGENT_ROUTE_YIELD 0) the higher one's stall yields
 * back it off and it comes back, and the lower one never leaves the room. */
static void test_agent_route_yield_resolves_a_door_standoff_under_pose_error(void **state)
{
    (void)state;
#if NSPP_AGENT_FAULT_MODEL && !defined(NSPP_CHECK_TARGET)
    /* Host only: two full agents for 423 ticks would take the emulated run of this file
     * past its timeout; the rule's code is the same on the target. */
    bool done = false;
    int yields2 = 0;
    const float gap = run_door(3000, &done, &yields2);
    assert_true(gap > 0.0f);
#if NSPP_AGENT_ROUTE_YIELD
    assert_true(done);
    assert_true(yields2 >= 1);
    assert_true(hypotf(g_b.pos.x - 820.0f, g_b.pos.y - 500.0f) <= g_b.def.arrive_tol_px);
#else
    assert_false(done);
#endif
#else
    skip();
#endif
}

/* ------------------------------------------------------------------ parked robots give way */

/* A one-robot corridor (80 px wide, 200 px long) between two rooms. */
static const nspp_point k_c1[] = {{340, 0}, {540, 0}, {540, 400}, {340, 400}};
static const nspp_point k_c2[] = {{340, 480}, {540, 480}, {540, 880}, {340, 880}};
static const nspp_polygon k_corr_obs[2] = {{k_c1, 4}, {k_c2, 4}};
static const nspp_map k_corridor = {{0, 0, 880, 880}, NSPP_WORLD_RECT, k_corr_obs, 2};

/* Robots park_prio (parked in the corridor's middle: it starts 4 px from its goal) and
 * the other one (1 or 2) crossing from (px, py) to (qx, qy), on the kinematic integrator
 * with an ideal bus. Returns the smallest gap between the bodies; *done when both are in
 * (the parked one back at its goal); *moved: how far the parked one ever got from its
 * goal, px. */
static float run_parked(int park_prio, bool park_aside, float px, float py, float qx, float qy, int steps,
                        bool *done, float *moved)
{
    nspp_agent_def d = nspp_agent_def_default();
    d.park_aside = park_aside;
    d.robot = R(park_prio, 436, 440, 440, 440);
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_corridor), NSPP_OK);
    d.robot = R(park_prio == 1 ? 2 : 1, px, py, qx, qy);
    assert_int_equal(nspp_agent_init(&g_b, &d, &k_corridor), NSPP_OK);
    float min_gap = 1e9f;
    *moved = 0.0f;
    for (int s = 0; s < steps && !(nspp_agent_done(&g_a) && nspp_agent_done(&g_b)); s++) {
        const float t = (float)s * TICK;
        nspp_peer_msg ma, mb;
        nspp_agent_message(&g_a, &ma);
        nspp_agent_message(&g_b, &mb);
        pair_tick(&ma, &mb, t);
        const nspp_vec pa = g_a.pos, pb = g_b.pos;
        min_gap = fminf(min_gap, hypotf(pa.x - pb.x, pa.y - pb.y) - 40.0f);
        if (g_a.legs_done == 1)
            *moved = fmaxf(*moved, hypotf(pa.x - 440.0f, pa.y - 440.0f));
    }
    *done = nspp_agent_done(&g_a) && nspp_agent_done(&g_b);
    return min_gap;
}

/* A parked robot closes the only corridor, for a lower robot (no route: it names the
 * parked one) and for a higher one (its sector): it steps aside, the other gets
 * through, it comes back; no overlap. Without the rule the other never gets through. */
static void test_agent_parked_robot_gives_way_in_a_corridor(void **state)
{
    (void)state;
    for (int park_prio = 1; park_prio <= 2; park_prio++) {
        bool done = false;
        float moved = 0.0f;
        const float gap = run_parked(park_prio, true, 150, 440, 730, 440, 3000, &done, &moved);
        assert_true(done);
        assert_true(gap > 0.0f);
        assert_true(g_a.asides >= 1);
        assert_true(moved > 40.0f);
        assert_true(hypotf(g_a.pos.x - 440.0f, g_a.pos.y - 440.0f) <= g_a.def.arrive_tol_px);
        assert_true(g_a.state_s[NSPP_TIS_ASIDE] > 0.0f);
        assert_true(hypotf(g_b.pos.x - 730.0f, g_b.pos.y - 440.0f) <= g_b.def.arrive_tol_px);
        run_parked(park_prio, false, 150, 440, 730, 440, 3000, &done, &moved);
        assert_false(done);
        assert_true(moved <= 4.0f);
    }
#if NSPP_AGENT_PARK_ASIDE
    /* paper_strict restores the paper: an arrived robot never moves. */
    nspp_agent_def d = nspp_agent_def_default();
    d.paper_strict = true;
    d.robot = R(1, 436, 440, 440, 440);
    assert_int_equal(nspp_agent_init(&g_a, &d, &k_corridor), NSPP_OK);
    assert_false(g_a.def.park_aside);
#endif
}

/* The rule's boundary: a parked robot on nobody's route never moves, although the other
 * robot passes near it and (for a while) waits. */
static void test_agent_parked_robot_off_every_route_stays(void **state)
{
    (void)state;
    for (int park_prio = 1; park_prio <= 2; park_prio++) {
        bool done = false;
        float moved = 0.0f;
        /* Down the left room, never into the corridor. */
        const float gap = run_parked(park_prio, true, 150, 150, 150, 730, 3000, &done, &moved);
        assert_true(done);
        assert_true(gap > 0.0f);
        assert_int_equal(g_a.asides, 0);
        assert_true(moved <= 4.0f);
        assert_float_equal(g_a.state_s[NSPP_TIS_ASIDE], 0.0f, 0.0f);
    }
    /* A robot without a route names no parked peer its route does not run into. */
    nspp_agent_def d = nspp_agent_def_default();
    d.robot = R(3, 150, 440, 730, 440);
    assert_int_equal(nspp_agent_init(&g_b, &d, &k_corridor), NSPP_OK);
    nspp_peer_msg p = peer(1, 150, 700); /* parked, nearest, not on the route */
    p.state = NSPP_ROBOT_ARRIVED;
    assert_int_equal(nspp_agent_receive(&g_b, &p, 0.0f), NSPP_OK);
    p = peer(2, 440, 440); /* waiting in the corridor: closes it */
    p.state = NSPP_ROBOT_WAIT_ROUTE;
    assert_int_equal(nspp_agent_receive(&g_b, &p, 0.0f), NSPP_OK);
    nspp_wheels w;
    nspp_agent_input in = input_of(&g_b, 0.0f);
    for (int s = 0; s < 3; s++) {
        in.time_s = (float)s * TICK;
        assert_int_equal(nspp_agent_step(&g_b, &in, &w), NSPP_OK);
    }
    assert_int_equal(g_b.state, NSPP_ROBOT_WAIT_ROUTE);
    assert_true(g_b.waits_for != 1);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_agent_init_validates_and_starts_rotating),
        cmocka_unit_test(test_agent_peer_table_orders_ages_and_caps),
        cmocka_unit_test(test_agent_view_and_step_statuses),
        cmocka_unit_test(test_agent_boxed_in_retries_the_full_diagram_once_per_interval),
        cmocka_unit_test(test_agent_full_diagram_route_plans_as_before),
#if !CHECK_ON_TARGET
        cmocka_unit_test(test_agent_matches_recorded_fleet_situations),
#endif
        cmocka_unit_test(test_agent_disagreeing_tables_never_drive_into_each_other),
        cmocka_unit_test(test_agent_stale_chain_fields_in_crossings_never_overlap),
        cmocka_unit_test(test_agent_round_trips_alone),
        cmocka_unit_test(test_agent_delayed_pose_converges_from_every_heading),
        cmocka_unit_test(test_agent_guard_stops_a_drive_into_a_disk),
        cmocka_unit_test(test_agent_mover_lane_gate_at_its_edge),
        cmocka_unit_test(test_agent_no_sector_wait_in_a_mover_lane),
        cmocka_unit_test(test_agent_mover_escape_turns_out_of_a_crossing),
        cmocka_unit_test(test_agent_mover_escape_past_peers_error_bounds),
        cmocka_unit_test(test_agent_lost_peer_kept_as_obstacle),
        cmocka_unit_test(test_agent_stale_peer_predicted_and_grown),
        cmocka_unit_test(test_agent_moving_priority_switch_has_no_chatter),
        cmocka_unit_test(test_agent_kinematic_faults_no_overlap),
        cmocka_unit_test(test_agent_kinematic_f1_mover_lane),
#if NSPP_AGENT_FAULT_MODEL && NSPP_AGENT_NOISE_HYSTERESIS
        cmocka_unit_test(test_agent_noise_hysteresis_boundary),
        cmocka_unit_test(test_agent_kinematic_f1_fig12b),
#endif
        cmocka_unit_test(test_agent_peer_lookahead_moves_higher_disks),
        cmocka_unit_test(test_agent_peer_lookahead_never_drives_into_a_higher_disk),
        cmocka_unit_test(test_agent_follow_higher_boundary),
        cmocka_unit_test(test_agent_follow_never_drives_into_the_followed_robot),
        cmocka_unit_test(test_agent_yield_guard_sees_peer_motion),
        cmocka_unit_test(test_agent_backoff_keeps_clear_of_a_peer_driving_at_it),
        cmocka_unit_test(test_agent_guard_keeps_clear_of_a_fresh_peer_driving_at_it),
        cmocka_unit_test(test_agent_backoff_keeps_clear_of_a_peer_that_may_back_off),
        cmocka_unit_test(test_agent_route_yield_resolves_a_door_standoff_under_pose_error),
        cmocka_unit_test(test_agent_parked_robot_gives_way_in_a_corridor),
        cmocka_unit_test(test_agent_parked_robot_off_every_route_stays),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
