/* One robot's NSPP controller (see include/nspp/agent.h, docs/agent.md). */
#include <math.h>
#include <string.h>

#include <nspp/agent.h>
#include <nspp/geom.h>

#include "nspp_math.h"

/* Gap between bodies, px, a yielding robot must not close to (below the planner margin). */
#define AGENT_GUARD_GAP_PX 1.0f
/* Reverse speed of a back-off, as a fraction of the robot's speed. */
#define AGENT_BACKOFF_SPEED 0.5f
/* Lower robots within this many sector radii join a yielding robot's view. */
#define AGENT_YIELD_REACH 2.0f
/* docs/paper.md#follow-higher: a followed peer drives at least this fraction of this
 * robot's speed, and this robot keeps this surface gap behind where it goes. */
#define AGENT_FOLLOW_MIN_SPEED 0.5f
#define AGENT_FOLLOW_GAP_PX 8.0f

static bool finite_f(float x)
{
    return x == x && fabsf(x) < 1e30f;
}

/* lo <= x <= hi; false for NaN. */
static bool in_f(float x, float lo, float hi)
{
    return x >= lo && x <= hi;
}

/* docs/paper.md#peer-lookahead (defined with the horizon rules below). */
static bool lookahead_def_ok(const nspp_agent_def *def);
static void strict_no_lookahead(nspp_agent *a);
static bool follow_def_ok(const nspp_agent_def *def);
static void strict_no_follow(nspp_agent *a);

static float dist_v(nspp_vec a, nspp_vec b)
{
    const float dx = a.x - b.x, dy = a.y - b.y;
    return sqrtf(dx * dx + dy * dy);
}

static nspp_point round_pt(nspp_vec v)
{
    nspp_point p;
    p.x = nspp_roundi(v.x);
    p.y = nspp_roundi(v.y);
    return p;
}

static nspp_disk disk_of(nspp_vec c, float r)
{
    nspp_disk d;
    d.c = c;
    d.r = r;
    return d;
}

/* A disk of radius r at c lies in the world and clear of every obstacle. */
static bool place_ok(const nspp_map *m, nspp_vec c, float r)
{
    if (!finite_f(c.x) || !finite_f(c.y))
        return false;
    const float x0 = (float)m->bounds.x0, y0 = (float)m->bounds.y0;
    const float x1 = (float)m->bounds.x1, y1 = (float)m->bounds.y1;
    if (m->shape == NSPP_WORLD_CIRCLE) {
        nspp_vec o;
        o.x = 0.5f * (x0 + x1);
        o.y = 0.5f * (y0 + y1);
        const float R = 0.5f * nspp_minf(x1 - x0, y1 - y0);
        if (dist_v(c, o) > R - r)
            return false;
    } else if (c.x < x0 + r || c.x > x1 - r || c.y < y0 + r || c.y > y1 - r) {
        return false;
    }
    for (int k = 0; k < m->n_obstacles; k++)
        if (nspp_geom_dist_point_polygon(c, m->obstacles[k].v, m->obstacles[k].n) < r)
            return false;
    return true;
}

/* ------------------------------------------------------------------ def, init */

#if !NSPP_AGENT_FAULT_MODEL || !NSPP_AGENT_MOVER_LANE
/* Without the mover lanes (docs/faults.md#mover-lanes) no robot is in one. */
static bool in_mover_lane(const nspp_agent *a)
{
    (void)a;
    return false;
}

static bool lane_gate_blocks(const nspp_agent *a, nspp_wheels w, float dt)
{
    (void)a;
    (void)w;
    (void)dt;
    return false;
}
#endif

#if NSPP_AGENT_FAULT_MODEL
/* Weight of a new pose measurement against the robot's own dead reckoning when poses are
 * noisy: 0.3 cuts the noise the law sees to about 40 % (a steady 1 px per 0.4 px of
 * per-tick wheel error). */
#define AGENT_POSE_BLEND 0.3f

/* The blended estimate's error over one measurement's: the blend passes
 * w / sqrt(1 - (1 - w)^2) = 0.42 of independent per-tick noise (w = AGENT_POSE_BLEND),
 * plus room for the dead reckoning between measurements (docs/faults.md#estimate-bound).
 * NSPP_AGENT_EST_BOUND 0: every pose as good as one measurement. */
#if NSPP_AGENT_EST_BOUND
#define AGENT_EST_FACTOR 0.5f
#else
#define AGENT_EST_FACTOR 1.0f
#endif

/* docs/paper.md#noise-hysteresis: the previous route is kept while no longer than the new
 * one by this times pose_error_px more: 1.5 x the blended estimate's 0.5 (the start's error
 * moves the two routes' lengths apart, the higher peers' disks carry their own). The
 * measurement's bound, not est_error_px: on maps with movers the testbed sizes the disks by
 * the whole measurement bound (pose_est_factor 1), but the estimate is no noisier there. */
#define AGENT_HYST_NOISE 0.75f

/* The error bound of a pose the agents steer by and broadcast (own and peers', which run
 * the same estimator), px: pose_error_px bounds one measurement. */
static float est_error_px(const nspp_agent_def *d)
{
    return d->pose_est_factor * d->pose_error_px;
}

/* docs/paper.md#route-yield: on when the stated pose error bound is a robot radius or
 * more (each robot's disk as a peer sees it is then grown by half a radius of estimate
 * error and by its speed over the message's age: a standing pair closes a door two robots
 * wide for each other). Below it, and under paper_strict, the chain rules are as before. */
static bool route_yield_on(const nspp_agent *a)
{
    return NSPP_AGENT_ROUTE_YIELD && !a->def.paper_strict && a->def.pose_error_px >= a->def.robot.radius_px;
}

static void fault_defaults(nspp_agent_def *d)
{
    d->pose_est_factor = AGENT_EST_FACTOR;
    d->max_msg_age_s = 0.5f;
    d->lost_growth_px = 40.0f;
    d->guard_gap_px = 0.5f;
}

/* The fault model's state (after the planner in the struct) starts at zero. */
static void fault_state_reset(nspp_agent *a)
{
    memset(&a->guard_stops, 0, sizeof *a - offsetof(nspp_agent, guard_stops));
}

/* paper_strict: the paper has no guard. */
static void strict_no_guard(nspp_agent *a)
{
    a->def.guard_gap_px = -1.0f;
}

/* A message from p: it is not lost (any more). */
static void peer_heard(nspp_peer *p)
{
    p->lost = false;
}

/* The planner keeps the pose error bound plus the guard's gap from the static map, so
 * the guard does not stop a robot that follows its plan (docs/faults.md#guard). */
static void add_error_margin(nspp_agent *a)
{
    if (a->def.pose_error_px > 0.0f)
        a->def.planner.margin_px += est_error_px(&a->def) + nspp_maxf(0.0f, a->def.guard_gap_px);
}

/* docs/agent.md#stated-error: with a stated pose error steering while driving is kept within
 * AGENT_FAULT_STEER_RAD and the higher peers' look-ahead and following are off. Measured
 * with them on under F1: ros_office had 7 robot-rack contacts and 6 of 8 robots in, Fig. 12d
 * took 2.20x its fault-free makespan (1.85x without them). */
#define AGENT_FAULT_STEER_RAD 0.35f
static void fault_limits(nspp_agent *a)
{
    if (!(a->def.pose_error_px > 0.0f))
        return;
    a->def.control.alpha_drive_rad = nspp_minf(a->def.control.alpha_drive_rad, AGENT_FAULT_STEER_RAD);
    a->def.peer_lookahead_s = 0.0f;
    a->def.follow_deg = 0.0f;
}

#if NSPP_AGENT_NOISE_HYSTERESIS
/* docs/paper.md#noise-hysteresis: a start and disks off by the estimate's bound change the
 * two routes' lengths by about as much; within it the previous route stays, so the robot
 * does not turn between two ways round an obstacle on noise alone. Not with a mover in
 * view: there the way that leaves its lane first matters more than a steady one. */
static void noise_hysteresis(nspp_agent *a)
{
    float h = a->def.planner.hysteresis_px;
    if (a->def.pose_error_px > 0.0f && !a->def.paper_strict && a->n_movers == 0)
        h += AGENT_HYST_NOISE * a->def.pose_error_px;
    a->planner.def.hysteresis_px = h;
}
#else
static void noise_hysteresis(nspp_agent *a)
{
    (void)a;
}
#endif

/* The stated fault bounds (docs/faults.md); NaN fails every test. */
static bool fault_def_ok(const nspp_agent_def *def)
{
    return in_f(def->pose_error_px, 0.0f, 1e4f) && in_f(def->pose_est_factor, 0.0f, 1.0f) &&
           in_f(def->heading_error_rad, 0.0f, 1.0f) &&
           in_f(def->pose_latency_s, 0.0f, 10.0f) && in_f(def->max_msg_age_s, 1e-30f, 1e6f) &&
           in_f(def->lost_growth_px, 0.0f, 1e6f) && in_f(def->guard_gap_px, -1e6f, 1e6f);
}
#else
/* Without the fault model the bounds are unused: zero, unchecked, never lost. */
static void fault_defaults(nspp_agent_def *d)
{
    (void)d;
}

static void peer_heard(nspp_peer *p)
{
    (void)p;
}

static void add_error_margin(nspp_agent *a)
{
    (void)a;
}

static void fault_limits(nspp_agent *a)
{
    (void)a;
}

static void strict_no_guard(nspp_agent *a)
{
    (void)a;
}

static void noise_hysteresis(nspp_agent *a)
{
    (void)a;
}

static void fault_state_reset(nspp_agent *a)
{
    (void)a;
}

static bool fault_def_ok(const nspp_agent_def *def)
{
    (void)def;
    return true;
}

static bool route_yield_on(const nspp_agent *a)
{
    (void)a;
    return false;
}
#endif

nspp_agent_def nspp_agent_def_default(void)
{
    nspp_agent_def d;
    /* Robot, paper_strict and the zero fault bounds start at zero. */
    memset(&d, 0, sizeof d);
    d.planner = nspp_planner_def_default();
    d.control = nspp_control_def_default();
    d.avoid = nspp_avoid_def_default();
    d.arrive_tol_px = 2.0f;
    d.waypoint_tol_px = 1.0f;
    d.resolve_chains = true;
    d.stall_s = 3.0f;
    d.cycle_s = 0.5f;
    d.yield_s = 3.0f;
    d.livelock = nspp_livelock_def_default();
    d.progress_px = 4.0f;
    d.mover_lookahead_s = 0.5f;
    /* The throughput defaults, measured together (docs/paper.md#follow-higher): steering
     * while driving, the higher peers' look-ahead, following a higher peer. Each is
     * ignored where its build switch is 0. */
#if NSPP_CONTROL_STEER
    d.control.alpha_drive_rad = 0.5f;
#endif
#if NSPP_AGENT_HORIZON
    d.peer_lookahead_s = 0.2f;
#endif
#if NSPP_AGENT_FOLLOW
    d.follow_deg = 60.0f;
#endif
#if NSPP_AGENT_RELEVANT_VIEW
    d.bounded_view = true; /* without the switch it has no effect: left false */
#endif
    d.backoff_max_s = 8.0f;
#if NSPP_AGENT_FULL_RETRY && NSPP_MAX_WINDOW_SITES > 0
    d.full_retry_s = 1.0f;
#endif
#if NSPP_AGENT_PARK_ASIDE
    d.park_aside = true; /* without the switch it has no effect: left false */
#endif
    fault_defaults(&d);
    return d;
}

static nspp_status validate_map(const nspp_map *m)
{
    if (m == NULL)
        return NSPP_ERR_INVALID;
    if (m->n_obstacles > NSPP_MAX_OBSTACLES)
        return NSPP_ERR_CAPACITY;
    if (m->n_obstacles < 0 || (m->n_obstacles > 0 && m->obstacles == NULL))
        return NSPP_ERR_INVALID;
    if (m->bounds.x0 >= m->bounds.x1 || m->bounds.y0 >= m->bounds.y1)
        return NSPP_ERR_INVALID;
    /* Every pose must fit the message's coordinates. */
    const float lim = NSPP_MSG_MAX_COORD_PX;
    if ((float)m->bounds.x0 < -lim || (float)m->bounds.y0 < -lim || (float)m->bounds.x1 > lim ||
        (float)m->bounds.y1 > lim)
        return NSPP_ERR_INVALID;
    for (int k = 0; k < m->n_obstacles; k++) {
        const nspp_status st = nspp_geom_polygon_validate(m->obstacles[k].v, m->obstacles[k].n);
        if (st != NSPP_OK)
            return st == NSPP_ERR_CAPACITY ? st : NSPP_ERR_INVALID;
    }
    return NSPP_OK;
}

nspp_status nspp_agent_def_validate(const nspp_agent_def *def, const nspp_map *map)
{
    NSPP_ASSERT(def != NULL);
    const nspp_status ms = validate_map(map);
    if (ms != NSPP_OK)
        return ms;
    if (nspp_avoid_def_validate(&def->avoid) != NSPP_OK)
        return NSPP_ERR_INVALID;
    /* Comparisons are false for NaN: each test also rejects it. */
    if (!in_f(def->arrive_tol_px, 0.0f, 1e6f) || def->arrive_tol_px == 0.0f || !in_f(def->waypoint_tol_px, 0.0f, 1e6f) ||
        !in_f(def->stall_s, 1e-30f, 1e30f) || !in_f(def->cycle_s, 0.0f, 1e30f) || !in_f(def->yield_s, 1e-30f, 1e30f) ||
        !in_f(def->progress_px, 0.0f, 1e30f) || !in_f(def->mover_lookahead_s, 0.0f, 1e6f) ||
        !in_f(def->backoff_max_s, 0.0f, 1e30f) || !follow_def_ok(def))
        return NSPP_ERR_INVALID;
#if NSPP_AGENT_FULL_RETRY && NSPP_MAX_WINDOW_SITES > 0
    if (!in_f(def->full_retry_s, 0.0f, 1e6f))
        return NSPP_ERR_INVALID;
#endif
    if (!fault_def_ok(def) || !nspp_livelock_def_valid(&def->livelock) || !lookahead_def_ok(def))
        return NSPP_ERR_INVALID;
    const nspp_robot_def *r = &def->robot;
    if (r->priority < 1 || r->priority > 65535 || !in_f(r->radius_px, 1e-30f, NSPP_MSG_MAX_RADIUS_PX) ||
        !in_f(r->speed_px_s, 1e-30f, NSPP_MSG_MAX_SPEED_PX_S) || !finite_f(r->heading_rad) || r->round_trips < 0 ||
        r->round_trips > 32767 || !finite_f(r->half_axle_px))
        return NSPP_ERR_INVALID;
    if (!place_ok(map, r->start, r->radius_px) || !place_ok(map, r->goal, r->radius_px))
        return NSPP_ERR_INVALID;
    return NSPP_OK;
}

NSPP_CONFIG_DEFINE_SYMBOL

nspp_status (nspp_agent_init)(nspp_agent *a, const nspp_agent_def *def, const nspp_map *map, size_t sizeof_agent)
{
    NSPP_ASSERT(a != NULL);
    NSPP_ASSERT(def != NULL);
    NSPP_CONFIG_CHECK(nspp_agent, sizeof_agent);
    const nspp_status vs = nspp_agent_def_validate(def, map);
    if (vs != NSPP_OK)
        return vs;
    const nspp_robot_def *r = &def->robot;
    /* Counters, times, wheels, the yield set, the peer table and the empty path start at zero. */
    memset(a, 0, offsetof(nspp_agent, planner));
    fault_state_reset(a);
    a->def = *def;
    if (def->paper_strict) {
        a->def.control.paper_strict = true;
        a->def.avoid.paper_strict = true;
        a->def.avoid.priority_mode = NSPP_PRIORITY_PATH;
        a->def.resolve_chains = false;
        a->def.mover_lookahead_s = 0.0f;
        strict_no_lookahead(a);
        strict_no_follow(a);
        strict_no_guard(a);
        a->def.park_aside = false;
    }
    a->map = map;
    a->pos = r->start;
    a->step_pos = r->start;
    a->heading_rad = nspp_control_wrap_angle(r->heading_rad);
    a->state = NSPP_ROBOT_ROTATING;
    a->legs_total = r->round_trips > 0 ? 2 * r->round_trips : 1;
    a->leg_start = r->start;
    a->leg_goal = r->goal;
    a->mode = NSPP_CONTROL_STOP;
    a->waits_for = 0;
    a->plan_status = NSPP_OK;
    a->half_axle_px = r->half_axle_px > 0.0f ? r->half_axle_px : r->radius_px;
    a->best_rho = dist_v(r->start, r->goal);
    a->def.planner.radius_px = r->radius_px;
    add_error_margin(a);
    fault_limits(a);
    a->def.control.half_axle_px = a->half_axle_px;
    return nspp_planner_init(&a->planner, &a->def.planner, map);
}

/* ------------------------------------------------------------------ peer table */

/* Position in `order` of the first slot whose priority is >= prio (binary search). */
static int order_lower_bound(const nspp_peer_table *t, int prio)
{
    int lo = 0, hi = t->n;
    while (lo < hi) {
        const int mid = (lo + hi) / 2;
        if (t->peers[t->order[mid]].msg.priority < prio)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

/* Slot of the peer with that priority, -1 when unknown. */
static int peer_slot(const nspp_peer_table *t, int prio)
{
    const int k = order_lower_bound(t, prio);
    return k < t->n && t->peers[t->order[k]].msg.priority == prio ? t->order[k] : -1;
}

const nspp_peer *nspp_agent_peer(const nspp_agent *a, int priority)
{
    NSPP_ASSERT(a != NULL);
    const int s = peer_slot(&a->peers, priority);
    return s >= 0 ? &a->peers.peers[s] : NULL;
}

nspp_status nspp_agent_receive(nspp_agent *a, const nspp_peer_msg *m, float now_s)
{
    NSPP_ASSERT(a != NULL);
    NSPP_ASSERT(m != NULL);
    if (m->priority == a->def.robot.priority || m->priority < 1 || !finite_f(now_s))
        return NSPP_ERR_INVALID;
    nspp_peer_table *t = &a->peers;
    const int k = order_lower_bound(t, m->priority);
    if (k < t->n && t->peers[t->order[k]].msg.priority == m->priority) {
        nspp_peer *p = &t->peers[t->order[k]];
        if (m->stamp_s < p->msg.stamp_s)
            return NSPP_OK; /* an older broadcast overtaken by a newer one */
        p->msg = *m;
        p->rx_time_s = now_s;
        peer_heard(p);
        return NSPP_OK;
    }
    if (t->n == NSPP_MAX_ROBOTS)
        return NSPP_ERR_CAPACITY;
    const int slot = t->n;
    t->peers[slot].msg = *m;
    t->peers[slot].rx_time_s = now_s;
    peer_heard(&t->peers[slot]);
    for (int j = t->n; j > k; j--)
        t->order[j] = t->order[j - 1];
    t->order[k] = (uint16_t)slot;
    t->n++;
    return NSPP_OK;
}

nspp_status nspp_agent_receive_bytes(nspp_agent *a, const uint8_t *buf, size_t len, float now_s)
{
    NSPP_ASSERT(a != NULL);
    nspp_peer_msg m;
    const nspp_status st = nspp_msg_decode(buf, len, &m);
    if (st != NSPP_OK)
        return st;
    return nspp_agent_receive(a, &m, now_s);
}

/* ------------------------------------------------------------------ views */

static const nspp_peer_msg *peer_at(const nspp_agent *a, int k)
{
    return &a->peers.peers[a->peers.order[k]].msg;
}

/* ------------------------------------------------------------------ fault model */

/* docs/faults.md. NSPP_AGENT_FAULT_MODEL 0 (config.h; the firmware image, for flash)
 * keeps the ideal-bus agent: messages taken as the present, no lost peers, no guard. */
#if NSPP_AGENT_FAULT_MODEL

/* Stamps have ms resolution on the wire: an age within it is no age. */
#define AGENT_STAMP_RES_S 0.001f

/* A peer as this robot must expect it `ahead_s` after now (docs/faults.md#peers): its
 * last message moved on by its speed over the message's age, grown by what it could have
 * moved since (its speed or this robot's, the larger) and by its pose error bound; a lost
 * peer stays where it was last seen and grows at this robot's speed up to lost_growth_px.
 * With exact, fresh messages this is the message's own disk.
 * expected: grown by the peer's own broadcast speed only (where it is if it keeps on), not
 * by the larger of it and this robot's (where it could be): the mover escape's test
 * (docs/faults.md#mover-lanes). */
static nspp_disk peer_disk_as(const nspp_agent *a, int k, float ahead_s, bool expected)
{
    const nspp_peer *p = &a->peers.peers[a->peers.order[k]];
    const nspp_peer_msg *m = &p->msg;
    float age = nspp_maxf(0.0f, a->time_s - m->stamp_s - AGENT_STAMP_RES_S);
    /* A stale message says nothing about the coming tick either: the guard adds it. */
    if (age > 0.0f || p->lost)
        age += ahead_s;
    nspp_disk d = disk_of(m->pos, m->radius_px + est_error_px(&a->def));
    /* An arrived peer never drives again (nor escapes a mover): it grows by nothing. */
    if (m->state == NSPP_ROBOT_ARRIVED)
        return d;
    if (p->lost) {
        d.r += nspp_minf(a->def.robot.speed_px_s * age, a->def.lost_growth_px);
    } else if (age > 0.0f) {
        float sn, cs;
        nspp_sincosf(m->heading_rad, &sn, &cs);
        d.c.x += m->v_px_s * age * cs;
        d.c.y += m->v_px_s * age * sn;
        d.r += (expected ? fabsf(m->v_px_s) : nspp_maxf(fabsf(m->v_px_s), a->def.robot.speed_px_s)) * age;
    }
    return d;
}

static nspp_disk peer_disk(const nspp_agent *a, int k, float ahead_s)
{
    return peer_disk_as(a, k, ahead_s, false);
}

/* The peer k-th by priority is lost. */
static bool peer_lost(const nspp_agent *a, int k)
{
    return a->peers.peers[a->peers.order[k]].lost;
}

/* The guard let this tick's motion pass: the next stop is a new one. */
static void guard_passed(nspp_agent *a)
{
    a->guarding = false;
}

/* Peers silent longer than max_msg_age_s become lost (counted once per silence). */
static void mark_lost(nspp_agent *a)
{
    for (int s = 0; s < a->peers.n; s++) {
        nspp_peer *p = &a->peers.peers[s];
        if (!p->lost && a->time_s - p->rx_time_s > a->def.max_msg_age_s) {
            p->lost = true;
            a->lost_events++;
        }
    }
}

/* Smallest gap between a disk of radius r at c and the boundary or an obstacle, px. */
static float map_gap(const nspp_map *m, nspp_vec c, float r)
{
    const float x0 = (float)m->bounds.x0, y0 = (float)m->bounds.y0;
    const float x1 = (float)m->bounds.x1, y1 = (float)m->bounds.y1;
    float g;
    if (m->shape == NSPP_WORLD_CIRCLE) {
        nspp_vec o;
        o.x = 0.5f * (x0 + x1);
        o.y = 0.5f * (y0 + y1);
        g = 0.5f * nspp_minf(x1 - x0, y1 - y0) - dist_v(c, o);
    } else {
        g = nspp_minf(nspp_minf(c.x - x0, x1 - c.x), nspp_minf(c.y - y0, y1 - c.y));
    }
    for (int k = 0; k < m->n_obstacles; k++)
        g = nspp_minf(g, nspp_geom_dist_point_polygon(c, m->obstacles[k].v, m->obstacles[k].n));
    return g - r;
}

/* This tick's end q closes the gap (r + the disk's radius) to disk d below floor_px, and
 * closer than from where the robot is now. */
static bool closes_below(nspp_vec now, nspp_vec q, nspp_disk d, float r, float floor_px)
{
    const float gap_next = dist_v(q, d.c) - r - d.r;
    return gap_next < floor_px && gap_next < dist_v(now, d.c) - r - d.r;
}

#if NSPP_AGENT_GUARD_MOTION
/* docs/agent.md#guard-peer-motion. A fresh message (no age) is the peer's present pose but
 * its last tick's wheels: it decides this tick from this robot's last message as this
 * robot does from its, so both may take the last step at each other. Its disk moved on by
 * its broadcast motion over the tick counts too (where it is still counts: it may stop);
 * a yielding peer standing without a route may back off this tick (backoff_wheels, at
 * this robot's speed: the peers run the same rules). A stale or lost peer's disk is moved
 * and grown already (peer_disk_as); an arrived one never drives. */
static bool peer_motion_blocks(const nspp_agent *a, int k, nspp_vec q, float r, float floor_px, float dt)
{
    const nspp_peer *p = &a->peers.peers[a->peers.order[k]];
    const nspp_peer_msg *m = &p->msg;
    if (p->lost || m->state == NSPP_ROBOT_ARRIVED || a->time_s - m->stamp_s - AGENT_STAMP_RES_S > 0.0f)
        return false;
    float v = m->v_px_s;
    if (v == 0.0f && m->yielding && m->state == NSPP_ROBOT_WAIT_ROUTE)
        v = -AGENT_BACKOFF_SPEED * a->def.robot.speed_px_s;
    if (v == 0.0f)
        return false;
    float sn, cs;
    nspp_sincosf(m->heading_rad, &sn, &cs);
    nspp_disk d = disk_of(m->pos, m->radius_px + est_error_px(&a->def));
    d.c.x += v * dt * cs;
    d.c.y += v * dt * sn;
    return closes_below(a->pos, q, d, r, floor_px);
}
#else
static bool peer_motion_blocks(const nspp_agent *a, int k, nspp_vec q, float r, float floor_px, float dt)
{
    (void)a;
    (void)k;
    (void)q;
    (void)r;
    (void)floor_px;
    (void)dt;
    return false;
}
#endif

/* The safety guard (docs/faults.md#guard), independent of the planner: does this tick's
 * motion bring the body closer than guard_gap_px to a peer's expected disk at the end of
 * the tick (own pose error added; a fresh message's disk also moved on by its broadcast
 * motion, peer_motion_blocks), to a mover's disk then, or closer than the gap to the
 * static map? Only motion that closes a gap counts, so a robot is never frozen where it
 * already is. A turn in place moves no centre and passes. expected: the peers' expected
 * disks instead of their possible ones (peer_disk_as). */
/* What stops this tick's motion: the first peer whose disk it closes on (its priority),
 * -1 for a mover or the map, 0 for nothing. slack_px: the peers' gaps counted that much
 * larger (mover_escape's second try). */
static int guard_blocker_by(const nspp_agent *a, nspp_wheels w, float dt, bool expected, float slack_px)
{
    if (a->def.guard_gap_px < 0.0f || fabsf(w.vr + w.vl) * dt < 1e-6f)
        return 0;
    nspp_vec q = a->pos;
    float h = a->heading_rad;
    nspp_control_integrate(&q, &h, w, a->half_axle_px, dt);
    const float r = a->def.robot.radius_px + est_error_px(&a->def), floor_px = a->def.guard_gap_px;
    for (int k = 0; k < a->peers.n; k++)
        if (closes_below(a->pos, q, peer_disk_as(a, k, dt, expected), r - slack_px, floor_px) ||
            peer_motion_blocks(a, k, q, r - slack_px, floor_px, dt))
            return peer_at(a, k)->priority;
    for (int k = 0; k < a->n_movers; k++) {
        const nspp_agent_mover *m = &a->movers[k];
        nspp_vec c;
        c.x = m->pos.x + m->vel.x * dt;
        c.y = m->pos.y + m->vel.y * dt;
        if (closes_below(a->pos, q, disk_of(c, m->radius_px), r, floor_px))
            return -1;
    }
    const float r0 = r;
    const float mg = map_gap(a->map, q, r0);
    return mg < floor_px && mg < map_gap(a->map, a->pos, r0) ? -1 : 0;
}

static bool guard_blocks_by(const nspp_agent *a, nspp_wheels w, float dt, bool expected, float slack_px)
{
    return guard_blocker_by(a, w, dt, expected, slack_px) != 0;
}

static bool guard_blocks_as(const nspp_agent *a, nspp_wheels w, float dt, bool expected)
{
    return guard_blocks_by(a, w, dt, expected, 0.0f);
}

static int guard_blocker(const nspp_agent *a, nspp_wheels w, float dt)
{
    return guard_blocker_by(a, w, dt, false, 0.0f);
}

static bool guard_blocks(const nspp_agent *a, nspp_wheels w, float dt)
{
    return guard_blocker(a, w, dt) != 0;
}

/* A pose estimate pose_latency_s old is moved on by the wheels sent since (oldest
 * first): with one tick of delay the law otherwise turns by the same error twice and
 * locks into a limit cycle around its point (docs/faults.md#own-pose). */
static void predict_own(nspp_agent *a)
{
    if (!(a->def.pose_latency_s > 0.0f))
        return;
    int k = 0;
    float acc = 0.0f;
    while (k < a->hist_n && acc + 0.5f * a->hist_dt[(a->hist_head - 1 - k + 2 * NSPP_AGENT_WHEEL_HISTORY) %
                                                     NSPP_AGENT_WHEEL_HISTORY] < a->def.pose_latency_s) {
        acc += a->hist_dt[(a->hist_head - 1 - k + 2 * NSPP_AGENT_WHEEL_HISTORY) % NSPP_AGENT_WHEEL_HISTORY];
        k++;
    }
    for (int j = k - 1; j >= 0; j--) {
        const int s = (a->hist_head - 1 - j + 2 * NSPP_AGENT_WHEEL_HISTORY) % NSPP_AGENT_WHEEL_HISTORY;
        nspp_control_integrate(&a->pos, &a->heading_rad, a->hist[s], a->half_axle_px, a->hist_dt[s]);
    }
}

/* With a stated pose error, the estimate the robot steers by blends the measurement with
 * its last estimate moved on by its last wheels: noise of a few px per tick otherwise
 * swings the heading error near every path point (docs/faults.md#own-pose). */
static void smooth_own(nspp_agent *a)
{
    if (!(a->def.pose_error_px > 0.0f) || a->hist_n == 0) {
        a->est_pos = a->pos;
        a->est_heading_rad = a->heading_rad;
        return;
    }
    const int s = (a->hist_head - 1 + NSPP_AGENT_WHEEL_HISTORY) % NSPP_AGENT_WHEEL_HISTORY;
    nspp_vec p = a->est_pos;
    float h = a->est_heading_rad;
    nspp_control_integrate(&p, &h, a->hist[s], a->half_axle_px, a->hist_dt[s]);
    p.x += AGENT_POSE_BLEND * (a->pos.x - p.x);
    p.y += AGENT_POSE_BLEND * (a->pos.y - p.y);
    h = nspp_control_wrap_angle(h + AGENT_POSE_BLEND * nspp_control_wrap_angle(a->heading_rad - h));
    a->pos = a->est_pos = p;
    a->heading_rad = a->est_heading_rad = h;
}

/* Closest approach over [0, T] of two points p0 apart whose relative velocity is v. */
static float closest_approach(nspp_vec p0, nspp_vec v, float T)
{
    const float vv = v.x * v.x + v.y * v.y;
    float t = vv > 0.0f ? -(p0.x * v.x + p0.y * v.y) / vv : 0.0f;
    t = nspp_minf(T, nspp_maxf(0.0f, t));
    nspp_vec q;
    q.x = p0.x + v.x * t;
    q.y = p0.y + v.y * t;
    return sqrtf(q.x * q.x + q.y * q.y);
}

/* The smallest gap to any mover over the horizon when the robot moves at s x its speed
 * along its heading (s = 0: stands), px. */
static float mover_margin(const nspp_agent *a, float s, float T)
{
    float sn, cs;
    nspp_sincosf(a->heading_rad, &sn, &cs);
    float worst = 1e30f;
    for (int k = 0; k < a->n_movers; k++) {
        const nspp_agent_mover *m = &a->movers[k];
        nspp_vec p0, v;
        p0.x = a->pos.x - m->pos.x;
        p0.y = a->pos.y - m->pos.y;
        v.x = s * a->def.robot.speed_px_s * cs - m->vel.x;
        v.y = s * a->def.robot.speed_px_s * sn - m->vel.y;
        worst = nspp_minf(worst, closest_approach(p0, v, T) - m->radius_px - a->def.robot.radius_px);
    }
    return worst;
}

#if NSPP_AGENT_MOVER_LANE
/* docs/faults.md#mover-lanes, docs/paper.md#mover-lanes: a mover's lane is its sweep over
 * this many mover lookaheads. */
#define AGENT_LANE_LOOKAHEADS 4.0f

/* Gap to a mover the lane rules keep beyond the bodies: the mover escape's. */
static float lane_need_px(const nspp_agent *a)
{
    return a->def.planner.margin_px + a->def.pose_error_px;
}

/* The lane rules apply with a stated pose error (the fault-free runs keep the rules of
 * before) and a mover lookahead (paper_strict has none). */
static float lane_horizon_s(const nspp_agent *a)
{
    return a->def.pose_error_px > 0.0f ? AGENT_LANE_LOOKAHEADS * a->def.mover_lookahead_s : 0.0f;
}

/* The robot at p stands in a mover's lane: within the mover's radius + its own + the
 * lane gap of the mover's sweep over the next H seconds (its centre along its velocity). */
static bool in_lane_at(const nspp_agent *a, nspp_vec p, float H)
{
    const float need = lane_need_px(a);
    for (int k = 0; k < a->n_movers; k++) {
        const nspp_agent_mover *m = &a->movers[k];
        nspp_vec p0, v;
        p0.x = p.x - m->pos.x;
        p0.y = p.y - m->pos.y;
        v.x = -m->vel.x;
        v.y = -m->vel.y;
        if (closest_approach(p0, v, H) < m->radius_px + a->def.robot.radius_px + need)
            return true;
    }
    return false;
}

/* Inside a lane a sector wait leaves the robot where the mover will be: it keeps to the
 * yield's contact guard there instead (and the safety guard after it). */
static bool in_mover_lane(const nspp_agent *a)
{
    const float H = lane_horizon_s(a);
    return H > 0.0f && in_lane_at(a, a->pos, H);
}

/* A robot outside every lane whose tick steps into one waits at its edge unless going
 * straight on at its speed keeps every mover the lane gap clear over the lane horizon:
 * it must not enter a lane it may have to stop in when the mover comes. */
static bool lane_gate_blocks(const nspp_agent *a, nspp_wheels w, float dt)
{
    const float H = lane_horizon_s(a);
    if (!(H > 0.0f) || a->n_movers == 0 || fabsf(w.vr + w.vl) * dt < 1e-6f || in_lane_at(a, a->pos, H))
        return false;
    nspp_vec q = a->pos;
    float h = a->heading_rad;
    nspp_control_integrate(&q, &h, w, a->half_axle_px, dt);
    return in_lane_at(a, q, H) && mover_margin(a, 1.0f, H) < lane_need_px(a);
}
#endif /* NSPP_AGENT_MOVER_LANE */

/* docs/faults.md#movers. Movers do not yield: a robot whose command (a wait, a guard
 * stop, no route, a turn in place, or a drive, taken as straight along its heading) lets
 * a mover come within the planner margin plus the pose error over the next
 * 2 x mover_lookahead_s drives out instead,
 * straight ahead or straight back at its speed, whichever keeps the mover farther, when
 * that tick keeps clear of the static map and of every peer (the guard's test). Without a
 * stated pose error, or without NSPP_AGENT_MOVER_TURN, the whole escape. */
static bool mover_escape_straight(nspp_agent *a, float dt, nspp_wheels *out)
{
    if (a->n_movers == 0 || a->def.guard_gap_px < 0.0f || a->state == NSPP_ROBOT_ARRIVED)
        return false;
    const float T = 2.0f * a->def.mover_lookahead_s;
    const float need = a->def.planner.margin_px + a->def.pose_error_px;
    const float stand = mover_margin(a, 0.5f * (out->vr + out->vl) / a->def.robot.speed_px_s, T);
    if (stand >= need)
        return false;
    const float ahead = mover_margin(a, 1.0f, T), back = mover_margin(a, -1.0f, T);
    const float s = ahead >= back ? 1.0f : -1.0f;
    if (nspp_maxf(ahead, back) <= stand)
        return false;
    nspp_wheels w;
    w.vl = w.vr = s * a->def.robot.speed_px_s;
    /* The guard without the movers: the point is to get away from them. With the lane
     * rules against the peers' expected disks (docs/faults.md#mover-lanes): the mover
     * comes for sure, a stale peer only may have moved. */
    const int n_movers = a->n_movers;
    a->n_movers = 0;
    const bool blocked = guard_blocks_as(a, w, dt, NSPP_AGENT_MOVER_LANE != 0);
    a->n_movers = n_movers;
    if (blocked)
        return false;
    *out = w;
    a->mover_escapes++;
    return true;
}


#if NSPP_AGENT_MOVER_TURN
/* docs/faults.md#mover-escape: the fixed ways out tried, evenly round the robot (22.5 deg
 * apart): on movers_cross under F2 twelve left a robot turning between two ways at a
 * lane's edge, eight twice as many runs with a contact. */
#define AGENT_ESCAPE_DIRS 16
/* The ways out are scored over this many times the trigger's horizon: over the trigger's
 * alone, a way that only keeps ahead of the mover along its lane scores as well as one
 * that leaves the lane. */
#define AGENT_ESCAPE_SCORE_SPAN 2.0f
/* A fixed direction within this of the heading (about the heading noise of F2, and the
 * turn of one tick) is driven as straight ahead or back. */
#define AGENT_ESCAPE_TURN_RAD 0.15f

/* The smallest gap to any mover over [0, T] when the robot first turns in place for
 * turn_s and then drives at its speed along dir, px. */
static float mover_margin_turned(const nspp_agent *a, float dir, float turn_s, float T)
{
    float sn, cs;
    nspp_sincosf(dir, &sn, &cs);
    const float v = a->def.robot.speed_px_s, t0 = nspp_minf(turn_s, T);
    float worst = 1e30f;
    for (int k = 0; k < a->n_movers; k++) {
        const nspp_agent_mover *m = &a->movers[k];
        nspp_vec p0, vm, p1, vr;
        p0.x = a->pos.x - m->pos.x;
        p0.y = a->pos.y - m->pos.y;
        vm.x = -m->vel.x;
        vm.y = -m->vel.y;
        /* Turning: the robot stands while the mover comes on. */
        float g = closest_approach(p0, vm, t0);
        /* Then driving along dir. */
        if (t0 < T) {
            p1.x = p0.x + vm.x * t0;
            p1.y = p0.y + vm.y * t0;
            vr.x = v * cs + vm.x;
            vr.y = v * sn + vm.y;
            g = nspp_minf(g, closest_approach(p1, vr, T - t0));
        }
        worst = nspp_minf(worst, g - m->radius_px - a->def.robot.radius_px);
    }
    return worst;
}

/* Would the guard, without the movers and against the peers' expected disks less
 * slack_px, stop the robot driving one tick at s x its speed facing `facing`? */
static bool escape_blocked(nspp_agent *a, float facing, float s, float dt, float slack_px)
{
    nspp_wheels w;
    w.vl = w.vr = s * a->def.robot.speed_px_s;
    const float h = a->heading_rad;
    const int n_movers = a->n_movers;
    a->heading_rad = facing;
    a->n_movers = 0;
    const bool blocked = guard_blocks_by(a, w, dt, NSPP_AGENT_MOVER_LANE != 0, slack_px);
    a->n_movers = n_movers;
    a->heading_rad = h;
    return blocked;
}

/* docs/faults.md#movers, docs/faults.md#mover-escape. Movers do not yield: a robot whose
 * command (a wait, a guard stop, no route, a turn in place, or a drive, taken as straight
 * along its heading) lets a mover come within the planner margin plus the pose error over
 * the next 2 x mover_lookahead_s moves out instead. Its ways out are AGENT_ESCAPE_DIRS
 * directions round it, each driven ahead or back, whichever needs the smaller turn in
 * place first (the turn's time counted, the mover coming on meanwhile), each only when
 * its first tick keeps clear of the static map and of every peer's expected disk. It
 * takes the one that keeps the mover farthest, a gap beyond the need counting as the
 * need (the straight ways win when they suffice), the smaller turn on a tie, and turns
 * towards it this tick or, when no turn is needed, drives it. When every way the guard
 * allows still ends in the mover's body, the peers' expected disks are taken without the
 * estimate's error bound once more (a contact the mover makes for sure against one a
 * peer's error bound makes possible). With ahead and back only, a robot whose way ahead a
 * peer closed stood where two lanes cross until both movers ran into it. */
__attribute__((noinline)) /* its frame stays off the step's planner path (stack budget) */
static bool mover_escape(nspp_agent *a, float dt, nspp_wheels *out)
{
    if (a->n_movers == 0 || a->def.guard_gap_px < 0.0f || a->state == NSPP_ROBOT_ARRIVED)
        return false;
    /* Without a stated pose error (every fault-free run) the straight escape of before:
     * movers_cross without faults took 19.53 s with this one against 18.13 s. */
    if (!(a->def.pose_error_px > 0.0f))
        return mover_escape_straight(a, dt, out);
    const float T = 2.0f * a->def.mover_lookahead_s;
    const float need = a->def.planner.margin_px + a->def.pose_error_px;
    const float stand = mover_margin(a, 0.5f * (out->vr + out->vl) / a->def.robot.speed_px_s, T);
    if (stand >= need)
        return false;
    const float v = a->def.robot.speed_px_s, omega = v / a->half_axle_px;
    float best = stand, best_turn = 0.0f, best_s = 0.0f;
    bool found = false;
    for (int pass = 0; pass < 2 && !(found && best >= 0.0f); pass++) {
        const float slack = pass == 0 ? 0.0f : est_error_px(&a->def);
        /* j < 2: straight ahead and back; then the fixed directions, faced ahead or back. */
        for (int j = 0; j < 2 + AGENT_ESCAPE_DIRS; j++) {
            float dir, turn = 0.0f;
            if (j < 2) {
                dir = a->heading_rad + (j == 0 ? 0.0f : NSPP_PI);
            } else {
                dir = (float)(j - 2) * (2.0f * NSPP_PI / (float)AGENT_ESCAPE_DIRS);
                turn = nspp_control_wrap_angle(dir - a->heading_rad);
                if (fabsf(turn) > 0.5f * NSPP_PI)
                    turn = nspp_control_wrap_angle(turn - NSPP_PI);
                /* Within a tick's turn of the heading: straight ahead or back covers it. */
                if (fabsf(turn) < AGENT_ESCAPE_TURN_RAD)
                    continue;
            }
            const bool back = fabsf(nspp_control_wrap_angle(dir - a->heading_rad - turn)) > 0.5f * NSPP_PI;
            const float score = nspp_minf(need, mover_margin_turned(a, dir, fabsf(turn) / omega,
                                                                    AGENT_ESCAPE_SCORE_SPAN * T));
            const bool better = score > best + 1e-3f ||
                                (found && score > best - 1e-3f && fabsf(turn) < fabsf(best_turn) - 1e-4f);
            const float s = back ? -1.0f : 1.0f;
            if (!better || escape_blocked(a, nspp_control_wrap_angle(a->heading_rad + turn), s, dt, slack))
                continue;
            best = score;
            best_turn = turn;
            best_s = s;
            found = true;
        }
    }
    if (!found)
        return false;
    nspp_wheels w;
    if (best_turn == 0.0f) {
        w.vl = w.vr = best_s * v;
    } else {
        /* Turn in place towards the way out, no further than it this tick. */
        const float rate = nspp_minf(omega, fabsf(best_turn) / dt) * a->half_axle_px;
        w.vr = best_turn > 0.0f ? rate : -rate;
        w.vl = -w.vr;
    }
    *out = w;
    a->mover_escapes++;
    return true;
}
#else
static bool mover_escape(nspp_agent *a, float dt, nspp_wheels *out)
{
    return mover_escape_straight(a, dt, out);
}
#endif /* NSPP_AGENT_MOVER_TURN */

/* The wheels of this step, for predict_own and smooth_own. */
static void remember_wheels(nspp_agent *a, const nspp_wheels *w, float dt)
{
    a->hist[a->hist_head] = *w;
    a->hist_dt[a->hist_head] = dt;
    a->hist_head = (a->hist_head + 1) % NSPP_AGENT_WHEEL_HISTORY;
    if (a->hist_n < NSPP_AGENT_WHEEL_HISTORY)
        a->hist_n++;
}

/* The wheel law with hysteresis: in forward mode a heading error within the noise bound
 * must not flip the robot into a turn in place. */
static nspp_control_mode wheel_law(const nspp_agent *a, nspp_vec target, float dt, nspp_wheels *w)
{
    nspp_control_def cd = a->def.control;
    /* docs/paper.md#follow-higher: with movers in view the paper's forward law, unless the
     * def keeps steering there (a fault model's wheel errors). */
    if (a->n_movers > 0 && !a->def.steer_near_movers)
        cd.alpha_drive_rad = 0.0f;
    if (a->mode == NSPP_CONTROL_FORWARD) {
        cd.alpha_switch_rad += 2.0f * a->def.heading_error_rad;
    } else if (cd.alpha_drive_rad > cd.alpha_switch_rad && a->n_movers == 0) {
        /* A turn in place ends within the heading error plus what the position error makes
         * of the bearing to the point (about e / rho rad): past the point's noise a tight band
         * is hit by chance only, and steering while driving takes up the rest. At most half
         * the steering band. Not with movers in view, where a robot's timing in a lane
         * decides contacts (docs/faults.md#own-pose). */
        const float e = est_error_px(&a->def), rho = dist_v(target, a->pos);
        cd.alpha_switch_rad = nspp_minf(0.5f * cd.alpha_drive_rad, cd.alpha_switch_rad + a->def.heading_error_rad +
                                                                       e / nspp_maxf(rho, e + 1.0f));
    }
    return nspp_control_steer(&cd, a->mode, a->pos, a->heading_rad, target, a->def.robot.speed_px_s, dt, w);
}


#else

static void remember_wheels(nspp_agent *a, const nspp_wheels *w, float dt)
{
    (void)a;
    (void)w;
    (void)dt;
}

static bool mover_escape(nspp_agent *a, float dt, nspp_wheels *out)
{
    (void)a;
    (void)dt;
    (void)out;
    return false;
}

static nspp_control_mode wheel_law(const nspp_agent *a, nspp_vec target, float dt, nspp_wheels *w)
{
#if NSPP_CONTROL_STEER
    nspp_control_def cd = a->def.control;
    if (a->n_movers > 0 && !a->def.steer_near_movers)
        cd.alpha_drive_rad = 0.0f; /* docs/paper.md#follow-higher */
    return nspp_control_wheel_speeds(&cd, a->pos, a->heading_rad, target, a->def.robot.speed_px_s, dt, w);
#else
    return nspp_control_wheel_speeds(&a->def.control, a->pos, a->heading_rad, target, a->def.robot.speed_px_s, dt, w);
#endif
}

static nspp_disk peer_disk(const nspp_agent *a, int k, float ahead_s)
{
    (void)ahead_s;
    const nspp_peer_msg *m = peer_at(a, k);
    return disk_of(m->pos, m->radius_px);
}

static void mark_lost(nspp_agent *a)
{
    (void)a;
}

static bool peer_lost(const nspp_agent *a, int k)
{
    (void)a;
    (void)k;
    return false;
}

static void guard_passed(nspp_agent *a)
{
    (void)a;
}

static bool guard_blocks(const nspp_agent *a, nspp_wheels w, float dt)
{
    (void)a;
    (void)w;
    (void)dt;
    return false;
}

static int guard_blocker(const nspp_agent *a, nspp_wheels w, float dt)
{
    (void)a;
    (void)w;
    (void)dt;
    return 0;
}

static void predict_own(nspp_agent *a)
{
    (void)a;
}

static void smooth_own(nspp_agent *a)
{
    (void)a;
}

#endif /* NSPP_AGENT_FAULT_MODEL */

/* ------------------------------------------------------------------ horizon */

#if NSPP_AGENT_HORIZON
/* docs/paper.md#peer-lookahead: on (a horizon is set and the two-tick contact constraint
 * of sector_rule applies: speed scaling on, no movers, not paper_strict) under moving
 * priority only: under path priority the higher robot stops for the lower one, which then
 * must not wait for it (on the kinematic circle-8 sample it deadlocked). */
static bool lookahead_on(const nspp_agent *a)
{
    const nspp_avoid_def *ad = &a->def.avoid;
    return NSPP_AGENT_SPEED_SCALING && a->def.peer_lookahead_s > 0.0f && !ad->paper_strict && ad->speed_scaling &&
           ad->priority_mode == NSPP_PRIORITY_MOVING && a->n_movers == 0;
}

/* A higher peer's disk d in the planning view: moved on along its heading by its broadcast
 * forward speed over peer_lookahead_s (a peer that stands, backs or is lost stays put). */
static nspp_disk lookahead_disk(const nspp_agent *a, int k, nspp_disk d)
{
    const nspp_peer_msg *p = peer_at(a, k);
    if (!lookahead_on(a) || p->priority > a->def.robot.priority || peer_lost(a, k) || !(p->v_px_s > 0.0f))
        return d;
    float sn, cs;
    nspp_sincosf(p->heading_rad, &sn, &cs);
    const float t = a->def.peer_lookahead_s * p->v_px_s;
    d.c.x += t * cs;
    d.c.y += t * sn;
    return d;
}

#if NSPP_AGENT_SPEED_SCALING /* used by sector_rule's speed scaling only */
/* The contact constraint against a higher peer that comes with the lookahead: over the next
 * two ticks the body stays AGENT_GUARD_GAP_PX out of its predicted disk (or, already
 * closer, does not close in). 0 when the lookahead is off. */
static int lookahead_guard(const nspp_agent *a, float dt, float *horizon, float *clear)
{
    if (!lookahead_on(a))
        return 0;
    *horizon = 2.0f * dt;
    *clear = AGENT_GUARD_GAP_PX;
    return 1;
}
#endif

/* docs/paper.md#yield-guard-motion: where a yielding robot is after this tick's wheels (the
 * arc: steering while driving turns as it drives) and where lower peer b may be by then
 * (its broadcast forward motion over two ticks: it reacts a tick late). */
static nspp_vec guard_own_next(const nspp_agent *a, nspp_wheels w, float dt)
{
    nspp_vec q = a->pos;
    float h = a->heading_rad;
    nspp_control_integrate(&q, &h, w, a->half_axle_px, dt);
    return q;
}

static float guard_peer_dist(const nspp_peer_msg *b, nspp_vec next, float dt)
{
    float sn, cs;
    nspp_sincosf(b->heading_rad, &sn, &cs);
    const float t = nspp_maxf(0.0f, b->v_px_s) * 2.0f * dt;
    nspp_vec q = b->pos;
    q.x += t * cs;
    q.y += t * sn;
    return nspp_minf(dist_v(next, b->pos), dist_v(next, q));
}

/* peer_lookahead_s: validated, and 0 under paper_strict. */
static bool lookahead_def_ok(const nspp_agent_def *def)
{
    return in_f(def->peer_lookahead_s, 0.0f, 2.0f);
}

static void strict_no_lookahead(nspp_agent *a)
{
    a->def.peer_lookahead_s = 0.0f;
}
#else
static nspp_disk lookahead_disk(const nspp_agent *a, int k, nspp_disk d)
{
    (void)a;
    (void)k;
    return d;
}

#if NSPP_AGENT_SPEED_SCALING
static int lookahead_guard(const nspp_agent *a, float dt, float *horizon, float *clear)
{
    (void)a;
    (void)dt;
    (void)horizon;
    (void)clear;
    return 0;
}
#endif

static nspp_vec ahead_of(const nspp_agent *a, float step);

static nspp_vec guard_own_next(const nspp_agent *a, nspp_wheels w, float dt)
{
    return ahead_of(a, 0.5f * (w.vr + w.vl) * dt);
}

static float guard_peer_dist(const nspp_peer_msg *b, nspp_vec next, float dt)
{
    (void)dt;
    return dist_v(next, b->pos);
}

/* Without the horizon rules the field is ignored. */
static bool lookahead_def_ok(const nspp_agent_def *def)
{
    (void)def;
    return true;
}

static void strict_no_lookahead(nspp_agent *a)
{
    (void)a;
}
#endif

/* Lower peer in slot s is in a yielding robot's view: latched when the yield starts. */
static bool yield_sees(const nspp_agent *a, int slot)
{
    return a->yield_left_s > 0.0f && nspp_robot_set_has(&a->yield_to, slot);
}

#if NSPP_AGENT_RELEVANT_VIEW && NSPP_MAX_WINDOW_SITES > 0
/* docs/paper.md#bounded-view. The box a windowed plan can look at: the
 * window around the start (a long leg, spliced) or the box of start and goal grown by
 * the window (a short one), as the planner draws them (planner.c splice_leg), grown by
 * the clearance the planner keeps. A disk that does not reach into it cannot touch an
 * edge, an exit or an attach segment of that plan. Without a window: the whole plane. */
typedef struct view_reach {
    bool bounded;
    float x0, y0, x1, y1;
} view_reach;

static view_reach view_reach_of(const nspp_agent *a)
{
    view_reach r;
    const float w = a->def.planner.window_px;
    r.bounded = a->def.bounded_view && w > 0.0f && !a->def.planner.paper_strict;
    const nspp_vec s = a->pos, g = a->leg_goal;
#if NSPP_ROADMAP_MAX_NODES > 0
    bool long_leg = a->planner.rm.n_nodes > 0 && (fabsf(g.x - s.x) > w || fabsf(g.y - s.y) > w);
#if NSPP_AGENT_STUCK_WINDOW
    long_leg = long_leg && !a->planner.splice_off; /* the leg's window: its box in view */
#endif
#else
    const bool long_leg = false;
#endif
    const float grow = w + a->def.planner.radius_px + a->def.planner.margin_px + 2.0f;
    r.x0 = (long_leg ? s.x : nspp_minf(s.x, g.x)) - grow;
    r.y0 = (long_leg ? s.y : nspp_minf(s.y, g.y)) - grow;
    r.x1 = (long_leg ? s.x : nspp_maxf(s.x, g.x)) + grow;
    r.y1 = (long_leg ? s.y : nspp_maxf(s.y, g.y)) + grow;
    return r;
}

/* Disk d reaches into the box (its centre within its radius of it). */
static bool view_relevant(const view_reach *r, nspp_disk d)
{
    if (!r->bounded)
        return true;
    const float dx = nspp_maxf(0.0f, nspp_maxf(r->x0 - d.c.x, d.c.x - r->x1));
    const float dy = nspp_maxf(0.0f, nspp_maxf(r->y0 - d.c.y, d.c.y - r->y1));
    return dx * dx + dy * dy <= d.r * d.r;
}

#else /* the paper's view: every mover and higher peer */
typedef struct view_reach {
    char unused;
} view_reach;

static view_reach view_reach_of(const nspp_agent *a)
{
    (void)a;
    view_reach r = {0};
    return r;
}

static bool view_relevant(const view_reach *r, nspp_disk d)
{
    (void)r;
    (void)d;
    return true;
}
#endif

/* Views other than the plan's (parked robots giving way, docs/agent.md#parked-robots). */
#define VIEW_PLAN 0       /* the plan's view (below) */
#define VIEW_NO_PARKED 1  /* without the arrived peers: the route they close */
#define VIEW_ALL_PEERS 2  /* every peer, lower ones too: a way that drives into nobody */

/* Paper §3.1, Fig. 4: movers, then every higher peer, then (yield) the near lower peers;
 * of them, those that can reach the plan (view_relevant; all of them without a window). */
#if NSPP_AGENT_FOLLOW
/* docs/paper.md#follow-higher: on with speed scaling under moving priority, away from movers
 * and not under paper_strict (the contact constraints of sector_rule keep the distance). */
static bool follow_on(const nspp_agent *a)
{
    const nspp_avoid_def *ad = &a->def.avoid;
    return NSPP_AGENT_SPEED_SCALING && a->def.follow_deg > 0.0f && !ad->paper_strict && ad->speed_scaling &&
           ad->priority_mode == NSPP_PRIORITY_MOVING && a->n_movers == 0;
}

/* Higher peer k drives away ahead of this robot on about its heading: its heading and the
 * bearing from this robot to it both within follow_deg of this robot's heading, and it
 * drives forward at AGENT_FOLLOW_MIN_SPEED of this robot's speed or more (not lost, not
 * waiting, not arrived). Such a peer is followed: left out of the planning view, kept out
 * of by speed (sector_rule). */
static bool follows(const nspp_agent *a, int k)
{
    const nspp_peer_msg *p = peer_at(a, k);
    if (!follow_on(a) || p->priority > a->def.robot.priority || peer_lost(a, k) ||
        p->state != NSPP_ROBOT_DRIVING || !(p->v_px_s >= AGENT_FOLLOW_MIN_SPEED * a->def.robot.speed_px_s))
        return false;
    const float lim = a->def.follow_deg * (NSPP_PI / 180.0f);
    const float dx = p->pos.x - a->pos.x, dy = p->pos.y - a->pos.y;
    if (!(dx * dx + dy * dy > 0.0f))
        return false;
    const float bearing = nspp_control_wrap_angle(nspp_atan2f(dy, dx) - a->heading_rad);
    const float rel = nspp_control_wrap_angle(p->heading_rad - a->heading_rad);
    return fabsf(bearing) <= lim && fabsf(rel) <= lim;
}

/* follow_deg: validated, and 0 under paper_strict. */
static bool follow_def_ok(const nspp_agent_def *def)
{
    return in_f(def->follow_deg, 0.0f, 90.0f);
}

static void strict_no_follow(nspp_agent *a)
{
    a->def.follow_deg = 0.0f;
}
#else
static bool follows(const nspp_agent *a, int k)
{
    (void)a;
    (void)k;
    return false;
}

/* Without the rule the field is ignored. */
static bool follow_def_ok(const nspp_agent_def *def)
{
    (void)def;
    return true;
}

static void strict_no_follow(nspp_agent *a)
{
    (void)a;
}
#endif

static int build_view_as(const nspp_agent *a, nspp_disk *disks, int max, int mode)
{
    int n = 0;
    const view_reach reach = view_reach_of(a);
    /* Plan around each mover's sweep over the lookahead, one disk centred half-way and
     * grown by half the travel: around its present disk alone a robot cuts in front of it. */
    const float h = 0.5f * a->def.mover_lookahead_s;
    for (int k = 0; k < a->n_movers; k++) {
        const nspp_agent_mover *m = &a->movers[k];
        nspp_vec c;
        c.x = m->pos.x + h * m->vel.x;
        c.y = m->pos.y + h * m->vel.y;
        const float speed = sqrtf(m->vel.x * m->vel.x + m->vel.y * m->vel.y);
        const nspp_disk d = disk_of(c, m->radius_px + h * speed);
        if (!view_relevant(&reach, d))
            continue;
        if (n < max)
            disks[n] = d;
        n++;
    }
    const int own = a->def.robot.priority;
    for (int k = 0; k < a->peers.n; k++) {
        const nspp_peer_msg *p = peer_at(a, k);
        /* A lost peer follows no rule this robot can see: everyone plans around it. */
        if (p->priority > own && !yield_sees(a, a->peers.order[k]) && !peer_lost(a, k) && mode != VIEW_ALL_PEERS)
            continue;
        if (mode == VIEW_NO_PARKED && p->state == NSPP_ROBOT_ARRIVED && !peer_lost(a, k))
            continue;
        if (follows(a, k))
            continue;
        const nspp_disk d = lookahead_disk(a, k, peer_disk(a, k, 0.0f));
        if (!view_relevant(&reach, d))
            continue;
        if (n < max)
            disks[n] = d;
        n++;
    }
    return n;
}

static int build_view(const nspp_agent *a, nspp_disk *disks, int max)
{
    return build_view_as(a, disks, max, VIEW_PLAN);
}

int nspp_agent_view(const nspp_agent *a, nspp_disk *disks, int max)
{
    NSPP_ASSERT(a != NULL);
    NSPP_ASSERT(disks != NULL || max <= 0);
    return build_view(a, disks, max);
}

/* ------------------------------------------------------------------ step */

static nspp_avoid_agent avoid_self(const nspp_agent *a)
{
    nspp_avoid_agent s;
    s.pos = a->pos;
    s.heading_rad = a->heading_rad;
    s.radius_px = a->def.robot.radius_px;
    s.priority = a->def.robot.priority;
    return s;
}

/* A lower peer for the sector rule: where it is expected now, its disk grown (peer_disk). */
static nspp_avoid_agent avoid_peer(const nspp_agent *a, int k)
{
    const nspp_peer_msg *p = peer_at(a, k);
    const nspp_disk d = peer_disk(a, k, 0.0f);
    nspp_avoid_agent s;
    s.pos = d.c;
    s.heading_rad = p->heading_rad;
    s.radius_px = d.r;
    s.priority = p->priority;
    return s;
}

/* The point `step` px ahead of the robot along its heading (negative: behind). */
static nspp_vec ahead_of(const nspp_agent *a, float step)
{
    float s, c;
    nspp_sincosf(a->heading_rad, &s, &c);
    nspp_vec p;
    p.x = a->pos.x + step * c;
    p.y = a->pos.y + step * s;
    return p;
}

#if NSPP_AGENT_HORIZON
/* Where a peer will be after dt at its broadcast speed along its heading. */
static nspp_vec ahead_of_peer(const nspp_peer_msg *b, float dt)
{
    float s, c;
    nspp_sincosf(b->heading_rad, &s, &c);
    nspp_vec p;
    p.x = b->pos.x + b->v_px_s * dt * c;
    p.y = b->pos.y + b->v_px_s * dt * s;
    return p;
}
#endif

/* While yielding the sector is replaced by a contact guard: the robot plans around the
 * near lower peers, and stops only if this tick's translation would bring it closer than
 * AGENT_GUARD_GAP_PX (below the planner's margin) to a lower peer. Returns the first
 * such peer's priority, 0 for none. */
static int guard_cause(const nspp_agent *a, nspp_wheels w, float dt)
{
    const nspp_vec next = guard_own_next(a, w, dt);
    const int own = a->def.robot.priority;
    for (int k = 0; k < a->peers.n; k++) {
        const nspp_peer_msg *b = peer_at(a, k);
        if (b->priority < own)
            continue;
        const float sum = a->def.robot.radius_px + b->radius_px;
        const float gap_now = dist_v(a->pos, b->pos) - sum;
        const float gap_next = guard_peer_dist(b, next, dt) - sum;
        if (gap_next < AGENT_GUARD_GAP_PX && gap_next < gap_now)
            return b->priority;
    }
    return 0;
}

/* Back-off of a yielding robot without a detour: reverse along its heading at
 * AGENT_BACKOFF_SPEED of its speed while the body stays clear of obstacles, the boundary
 * (radius + margin) and every peer and mover (sum of radii + margin), where it is and
 * (NSPP_AGENT_HORIZON) where its broadcast motion takes it this tick, or at least gets no
 * closer to any of them. Writes the wheels and returns true when it may move. */
static bool backoff_wheels(const nspp_agent *a, float dt, nspp_wheels *out)
{
    const float v = -AGENT_BACKOFF_SPEED * a->def.robot.speed_px_s;
    const float margin = a->def.planner.margin_px;
    const float r = a->def.robot.radius_px;
    const nspp_vec q = ahead_of(a, v * dt);
    if (!place_ok(a->map, q, r + margin) && !place_ok(a->map, q, r))
        return false;
    for (int k = 0; k < a->peers.n + a->n_movers; k++) {
        const bool peer = k < a->peers.n;
        const nspp_vec c = peer ? peer_at(a, k)->pos : a->movers[k - a->peers.n].pos;
        const float rr = peer ? peer_at(a, k)->radius_px : a->movers[k - a->peers.n].radius_px;
        const float need = r + rr + margin;
        const float now = dist_v(a->pos, c), next = dist_v(q, c);
        if (next < need && next < now)
            return false;
#if NSPP_AGENT_HORIZON
        /* Its peers decide this tick from this robot's last message (it stood or turned
         * there), so they close in as they drive: the back-off keeps the margin to where
         * each peer and mover will be too (docs/paper.md#yield-guard-motion). */
        nspp_vec cn = c;
        if (peer) {
            cn = ahead_of_peer(peer_at(a, k), dt);
        } else {
            cn.x += a->movers[k - a->peers.n].vel.x * dt;
            cn.y += a->movers[k - a->peers.n].vel.y * dt;
        }
        const float next_moved = dist_v(q, cn);
        if (next_moved < need && next_moved < now)
            return false;
#endif
    }
    nspp_wheels w;
    w.vl = w.vr = v;
    /* The guard's test too: a back-off must not graze the map or a disk within the pose
     * error (docs/faults.md#guard). */
    if (guard_blocks(a, w, dt))
        return false;
    *out = w;
    return true;
}

/* Nearest higher peer (gap between bodies): the usual reason for a missing route. */
static int nearest_higher(const nspp_agent *a)
{
    int best = 0;
    float best_gap = 0.0f;
    for (int k = 0; k < a->peers.n; k++) {
        const nspp_peer_msg *p = peer_at(a, k);
        if (p->priority > a->def.robot.priority)
            break;
        const float gap = dist_v(a->pos, p->pos) - p->radius_px;
        if (best == 0 || gap < best_gap) {
            best = p->priority;
            best_gap = gap;
        }
    }
    return best;
}

/* The next path point to steer at: the first one farther than the waypoint tolerance. */
static nspp_vec steer_target(const nspp_agent *a)
{
    for (int k = 1; k < a->path.n; k++) {
        const nspp_vec q = nspp_vec_of(a->path.p[k]);
        if (dist_v(q, a->pos) > a->def.waypoint_tol_px)
            return q;
    }
    return a->leg_goal;
}

#if NSPP_AGENT_TIME_IN_STATE
/* The time-in-state bucket of a state (the guard's is given by its caller). */
static nspp_agent_tis tis_of(nspp_robot_state s)
{
    switch (s) {
    case NSPP_ROBOT_ROTATING:
        return NSPP_TIS_ROTATING;
    case NSPP_ROBOT_WAIT_SECTOR:
        return NSPP_TIS_SECTOR;
    case NSPP_ROBOT_WAIT_ROUTE:
        return NSPP_TIS_ROUTE;
    case NSPP_ROBOT_YIELDING:
        return NSPP_TIS_YIELD;
    default:
        return NSPP_TIS_DRIVING;
    }
}

#define TIS_OF(s) tis_of(s)
#define TIS_ADD(a, bucket, dt) ((a)->state_s[(bucket)] += (dt))
#else
/* Without the counters the buckets stay at zero. */
#define TIS_OF(s) NSPP_TIS_DRIVING
#define TIS_ADD(a, bucket, dt) ((void)0)
#endif

static nspp_agent_tis aside_bucket(const nspp_agent *a, nspp_agent_tis bucket);

/* set_state with the time of this tick in `bucket` (NSPP_TIS_ASIDE while away from its
 * goal after arriving). */
static void set_state_as(nspp_agent *a, nspp_robot_state s, nspp_agent_tis bucket, float dt)
{
    bucket = aside_bucket(a, bucket);
    TIS_ADD(a, bucket, dt);
    (void)bucket;
    if (s == NSPP_ROBOT_WAIT_SECTOR) {
        if (a->state != NSPP_ROBOT_WAIT_SECTOR)
            a->sector_waits++;
        a->sector_wait_s += dt;
    } else if (s == NSPP_ROBOT_WAIT_ROUTE) {
        if (a->state != NSPP_ROBOT_WAIT_ROUTE)
            a->route_waits++;
        a->route_wait_s += dt;
    }
    a->wait_time_s = (s == NSPP_ROBOT_WAIT_SECTOR || s == NSPP_ROBOT_WAIT_ROUTE) ? a->wait_time_s + dt : 0.0f;
    a->state = s;
}

static void set_state(nspp_agent *a, nspp_robot_state s, float dt)
{
    set_state_as(a, s, TIS_OF(s), dt);
}

/* ------------------------------------------------------------------ parked robots give way */

#if NSPP_AGENT_PARK_ASIDE
/* docs/paper.md#parked-give-way. Phases of nspp_agent.aside; from ASIDE_LEAVE on the
 * robot is away from its goal (its time goes to NSPP_TIS_ASIDE). */
enum {
    ASIDE_NONE = 0,    /* parked at its goal, or not arrived yet */
    ASIDE_SEARCH,      /* parked at its goal, looking for a spot */
    ASIDE_LEAVE,       /* telling its peers it drives again, then to the spot */
    ASIDE_LEAVE_BACK,  /* the same, then back to its goal */
    ASIDE_GO,          /* driving to the spot */
    ASIDE_PARKED,      /* parked at the spot */
    ASIDE_SEARCH_AWAY, /* parked at the spot, looking for another one */
    ASIDE_RETURN       /* driving back to its goal */
};
/* Named as a blocker this long while parked (the chain rule's stall_s): step aside, not
 * for a peer's passing stop. */
#define AGENT_ASIDE_AFTER_S 2.0f
/* Aside and named by nobody this long: go back once the goal is free and the peer it
 * stepped aside for is no longer coming; after AGENT_ASIDE_GIVE_UP of these, regardless. */
#define AGENT_ASIDE_CLEAR_S 2.0f
#define AGENT_ASIDE_GIVE_UP 4.0f
/* The spot search: square rings of one radius step around where it is, one ring a tick,
 * at most this many (24 radii: 480 px for a 20 px robot). */
#define AGENT_ASIDE_RINGS 24
/* Steps aside after its last arrival, at most. */
#define AGENT_ASIDE_MAX 8
/* Points of the passage test around a spot. */
#define AGENT_ASIDE_RING_PTS 32
/* Reachability plans per tick of the search. */
#define AGENT_ASIDE_PLANS 2

/* A parked peer (arrived, not lost) is in its table. */
static bool any_parked(const nspp_agent *a)
{
    for (int k = 0; k < a->peers.n; k++)
        if (peer_at(a, k)->state == NSPP_ROBOT_ARRIVED && !peer_lost(a, k))
            return true;
    return false;
}

/* docs/paper.md#door-mouth-retry. A plan from here to g in view; with no route while a
 * parked peer is about, once more without the robot's own site (the planner does that
 * itself with its sites off the outline). Standing in a door's mouth off its centre line,
 * the own site's cell covers the mouth: its edges are bisectors with one wall's sites, in
 * blocked cells, and the door's centre line starts beyond the robot's sight, so it waits
 * for ever before an open door (the door a parked robot left). At most one more plan. */
static nspp_status plan_to(nspp_agent *a, const nspp_view *view, nspp_vec g)
{
    nspp_planner *p = &a->planner;
    const nspp_status st = nspp_planner_plan(p, view, round_pt(a->pos), round_pt(g), &a->scratch_path);
    if (st != NSPP_ERR_NO_PATH || !a->def.park_aside || !p->def.own_site || p->def.paper_strict ||
        p->stats.n_vertices == 0 || p->stats.own_site_retry || !any_parked(a))
        return st;
    p->def.own_site = false;
    const nspp_status st2 = nspp_planner_plan(p, view, round_pt(a->pos), round_pt(g), &a->scratch_path);
    p->def.own_site = true;
    return st2;
}

/* The goal of its last leg: one leg ends at the goal, 2n legs at the start. */
static nspp_vec final_goal(const nspp_agent *a)
{
    return (a->legs_total & 1) ? a->def.robot.goal : a->def.robot.start;
}

/* The highest peer that names this robot as what it waits for (without a route, or
 * stopped by its sector: then within its sector's radius of this robot), as its
 * position in priority order; -1 for none, and after AGENT_ASIDE_MAX steps aside (a
 * stale or false name cannot keep it away for ever). */
static int blamed_by(const nspp_agent *a)
{
    const int own = a->def.robot.priority;
    if (a->asides >= AGENT_ASIDE_MAX)
        return -1;
    for (int k = 0; k < a->peers.n; k++) {
        const nspp_peer_msg *p = peer_at(a, k);
        if (p->waits_for != own || peer_lost(a, k))
            continue;
        const float reach = a->def.avoid.sector_h * p->radius_px + a->def.robot.radius_px;
        if (p->state == NSPP_ROBOT_WAIT_ROUTE || (p->state == NSPP_ROBOT_WAIT_SECTOR && dist_v(p->pos, a->pos) < reach))
            return k;
    }
    return -1;
}

/* A robot of this one's size could stand at c, `extra` px to spare: the static map (the
 * planner's grid, dilated by radius and margin) and the peers, every one with `all`,
 * else only the parked ones (the others move on). */
static bool stand_ok(const nspp_agent *a, nspp_vec c, float extra, bool all)
{
    if (!nspp_grid_point_free(nspp_planner_grid(&a->planner), round_pt(c)))
        return false;
    const float r = a->def.robot.radius_px + a->def.planner.margin_px + extra;
    for (int k = 0; k < a->peers.n; k++) {
        const nspp_peer_msg *p = peer_at(a, k);
        if ((all || p->state == NSPP_ROBOT_ARRIVED) && dist_v(c, p->pos) < r + p->radius_px)
            return false;
    }
    return true;
}

/* Parked at s, this robot would cut a passage: the places where a peer of its size could
 * stand just clear of it, on a ring around s, form two or more arcs, so a way between
 * them runs through s (a corridor, a door, a gap between parked robots). One arc (a
 * wall, a corner, a pocket) or a free ring: a peer can go round it. */
static bool cuts_passage(const nspp_agent *a, nspp_vec s)
{
    const float R = 2.0f * (a->def.robot.radius_px + a->def.planner.margin_px) + (float)a->def.planner.cell_px;
    float sn, cs;
    nspp_sincosf(2.0f * NSPP_PI / (float)AGENT_ASIDE_RING_PTS, &sn, &cs);
    float ux = 1.0f, uy = 0.0f;
    int arcs = 0;
    bool first = false, prev = false;
    for (int i = 0; i < AGENT_ASIDE_RING_PTS; i++) {
        nspp_vec q;
        q.x = s.x + R * ux;
        q.y = s.y + R * uy;
        const bool f = stand_ok(a, q, 0.0f, false);
        if (i == 0)
            first = f;
        else if (f && !prev)
            arcs++;
        prev = f;
        const float nx = ux * cs - uy * sn;
        uy = ux * sn + uy * cs;
        ux = nx;
    }
    if (first && !prev)
        arcs++;
    return arcs >= 2;
}

/* Candidate i (0 .. 8k-1) of the square ring k around c, `step` px apart. */
static nspp_vec ring_point(nspp_vec c, int k, int i, float step)
{
    const int side = i / (2 * k), off = i % (2 * k);
    int dx = -k + off, dy = -k;
    if (side == 0) {
        dx = k;
        dy = -k + off;
    } else if (side == 1) {
        dx = k - off;
        dy = k;
    } else if (side == 2) {
        dx = -k;
        dy = k - off;
    }
    nspp_vec p;
    p.x = c.x + step * (float)dx;
    p.y = c.y + step * (float)dy;
    return p;
}

/* The spot s lies ahead of the peer it steps aside for, on the line it heads along
 * (within both radii and the margin, one more radius to spare): where that peer goes
 * next, whatever its route beyond. */
static bool ahead_of_client(const nspp_agent *a, nspp_vec s)
{
    const nspp_peer *p = nspp_agent_peer(a, a->aside_for);
    if (p == NULL)
        return false;
    float sn, cs;
    nspp_sincosf(p->msg.heading_rad, &sn, &cs);
    const float dx = s.x - p->msg.pos.x, dy = s.y - p->msg.pos.y;
    const float along = dx * cs + dy * sn, across = fabsf(dy * cs - dx * sn);
    return along > 0.0f && across < 2.0f * a->def.robot.radius_px + p->msg.radius_px + a->def.planner.margin_px;
}

/* A spot to step aside to: off its present disk, a radius clear of every peer, not ahead
 * of the peer it steps aside for, cutting no passage (the first pass over the rings; the
 * second takes any spot), and reachable in a view of every peer. */
static bool spot_ok(nspp_agent *a, nspp_vec s)
{
    const float r = a->def.robot.radius_px;
    /* The map exactly: it stops up to arrive_tol_px off the spot, and a grid cell's
     * centre says nothing of the rest of the cell. */
    const float keep = r + a->def.planner.margin_px + a->def.arrive_tol_px + 1.0f;
    return dist_v(s, a->pos) >= 2.0f * r && stand_ok(a, s, r, true) && !ahead_of_client(a, s) &&
           (a->aside_ring > AGENT_ASIDE_RINGS || !cuts_passage(a, s)) && place_ok(a->map, s, keep);
}

static bool reachable(nspp_agent *a, nspp_vec s)
{
    nspp_view view;
    view.n_disks = build_view_as(a, a->disks, NSPP_MAX_DISKS, VIEW_ALL_PEERS);
    view.disks = a->disks;
    view.prev = NULL;
    if (view.n_disks > NSPP_MAX_DISKS)
        return false;
    return plan_to(a, &view, s) == NSPP_OK;
}

/* One tick of the search: the rest of one ring (aside_ring counts the rings of both
 * passes), at most AGENT_ASIDE_PLANS plans. True with leg_goal at the spot found. */
static bool aside_search(nspp_agent *a)
{
    const int k = a->aside_ring > AGENT_ASIDE_RINGS ? a->aside_ring - AGENT_ASIDE_RINGS : a->aside_ring;
    int plans = 0;
    for (; a->aside_cand < 8 * k; a->aside_cand++) {
        const nspp_vec s = ring_point(a->pos, k, a->aside_cand, a->def.robot.radius_px);
        if (!spot_ok(a, s))
            continue;
        if (plans == AGENT_ASIDE_PLANS)
            return false;
        plans++;
        if (reachable(a, s)) {
            a->leg_goal = s;
            return true;
        }
    }
    a->aside_ring++;
    a->aside_cand = 0;
    return false;
}

/* Aside, may it go back? Its goal is clear of every peer, and the peer it stepped aside
 * for has arrived, is lost, or is farther than a sector radius from the goal and not
 * heading for it (after AGENT_ASIDE_GIVE_UP clear periods, only the goal counts). */
static bool way_back_clear(const nspp_agent *a)
{
    const nspp_vec g = final_goal(a);
    const float r = a->def.robot.radius_px;
    const float reach = a->def.avoid.sector_h * r;
    const bool patient = -a->aside_t < AGENT_ASIDE_GIVE_UP * AGENT_ASIDE_CLEAR_S;
    for (int k = 0; k < a->peers.n; k++) {
        const nspp_peer_msg *p = peer_at(a, k);
        const float d = dist_v(g, p->pos);
        /* Room to park beside it with half a radius to spare: a neighbour's goal one
         * robot width away (a warehouse aisle's end) leaves the goal clear. */
        if (d < 1.5f * r + a->def.planner.margin_px + p->radius_px)
            return false;
        if (!patient || p->priority != a->aside_for || p->state == NSPP_ROBOT_ARRIVED || peer_lost(a, k))
            continue;
#if NSPP_AGENT_ROUTE_YIELD
        /* docs/paper.md#route-yield: it still has no route, the way may be shut by more than
         * one parked robot, each named in turn: stay while it waits (patient only). */
        if (p->state == NSPP_ROBOT_WAIT_ROUTE && route_yield_on(a))
            return false;
#endif
        float sn, cs;
        nspp_sincosf(p->heading_rad, &sn, &cs);
        const float toward = p->v_px_s * ((g.x - p->pos.x) * cs + (g.y - p->pos.y) * sn);
        if (d < reach + p->radius_px || toward > 0.0f)
            return false;
    }
    return true;
}

/* The rule of a parked robot (state ARRIVED), once a tick. True when it leaves now. */
static bool park_rule(nspp_agent *a, float dt)
{
    if (!a->def.park_aside)
        return false;
    const int k = blamed_by(a);
    if (a->aside == ASIDE_SEARCH || a->aside == ASIDE_SEARCH_AWAY) {
        const uint8_t parked = a->aside == ASIDE_SEARCH ? ASIDE_NONE : ASIDE_PARKED;
        if (k < 0 || a->aside_ring > 2 * AGENT_ASIDE_RINGS) {
            /* Nobody waits any more, or no spot: stay (and search again if still named). */
            a->aside = parked;
            a->aside_t = 0.0f;
            return false;
        }
        if (!aside_search(a))
            return false;
        a->aside = ASIDE_LEAVE;
        a->asides++;
        return true;
    }
    if (k >= 0) {
        a->aside_t = nspp_maxf(a->aside_t, 0.0f) + dt;
        if (a->aside_t >= AGENT_ASIDE_AFTER_S) {
            a->aside_for = (uint16_t)peer_at(a, k)->priority;
            a->aside = a->aside == ASIDE_NONE ? ASIDE_SEARCH : ASIDE_SEARCH_AWAY;
            a->aside_ring = 1;
            a->aside_cand = 0;
        }
        return false;
    }
    a->aside_t = nspp_minf(a->aside_t, 0.0f) - dt;
    if (a->aside == ASIDE_PARKED && -a->aside_t >= AGENT_ASIDE_CLEAR_S && way_back_clear(a)) {
        a->aside = ASIDE_LEAVE_BACK;
        a->leg_goal = final_goal(a);
        return true;
    }
    return false;
}

/* Leaving a parking spot: a new leg towards leg_goal (progress, chains and live-lock
 * start afresh); the peers believe an arrived robot stands still, so first it broadcasts
 * that it drives (ASIDE_LEAVE*) for max_msg_age_s: by then every peer has heard it or
 * takes it for lost, and grows its disk either way. */
static void aside_leave(nspp_agent *a)
{
    a->path.n = 0;
    a->aside_t = 0.0f;
    a->best_rho = dist_v(a->pos, a->leg_goal);
    a->noprog_s = 0.0f;
    a->yield_left_s = 0.0f;
    a->cycle_time_s = 0.0f;
    nspp_livelock_reset(&a->livelock);
}

/* The leaving pause of a parked robot: true while it stands (wheels zero). A drive aside
 * that makes no progress for twice stall_s turns back. */
static bool aside_pause(nspp_agent *a, float dt)
{
    if (a->aside == ASIDE_GO && a->noprog_s >= 2.0f * a->def.stall_s) {
        a->aside = ASIDE_RETURN;
        a->leg_goal = final_goal(a);
        aside_leave(a);
    }
    if (a->aside != ASIDE_LEAVE && a->aside != ASIDE_LEAVE_BACK)
        return false;
    a->aside_t += dt;
    if (a->aside_t < nspp_maxf(a->def.max_msg_age_s, dt)) {
        a->mode = NSPP_CONTROL_STOP;
        set_state(a, NSPP_ROBOT_DRIVING, dt);
        return true;
    }
    a->aside = a->aside == ASIDE_LEAVE ? ASIDE_GO : ASIDE_RETURN;
    a->aside_t = 0.0f;
    return false;
}

/* Reached the spot or its goal again: parked (state ARRIVED, no leg counted). */
static bool aside_arrive(nspp_agent *a)
{
    if (a->aside != ASIDE_GO && a->aside != ASIDE_RETURN)
        return false;
    a->aside = a->aside == ASIDE_GO ? ASIDE_PARKED : ASIDE_NONE;
    a->aside_t = 0.0f;
    return true;
}

/* Time aside goes to its own bucket. */
static nspp_agent_tis aside_bucket(const nspp_agent *a, nspp_agent_tis bucket)
{
    return a->aside >= ASIDE_LEAVE ? NSPP_TIS_ASIDE : bucket;
}

/* The parked higher peer that closes this robot's route: the first one that the route
 * planned without the parked peers runs into (within both radii and the margin). 0 when
 * the plan failed for another reason, no parked higher peer is in view, or that route
 * does not exist either. One more plan per tick without a route. */
static int parked_blocker(nspp_agent *a)
{
    const int own = a->def.robot.priority;
    if (!a->def.park_aside || a->plan_status != NSPP_ERR_NO_PATH)
        return 0;
    bool any = false;
    for (int k = 0; k < a->peers.n && !any; k++)
        any = peer_at(a, k)->priority < own && peer_at(a, k)->state == NSPP_ROBOT_ARRIVED && !peer_lost(a, k);
    if (!any)
        return 0;
    nspp_view view;
    view.n_disks = build_view_as(a, a->disks, NSPP_MAX_DISKS, VIEW_NO_PARKED);
    view.disks = a->disks;
    view.prev = NULL;
    nspp_status pst = NSPP_ERR_CAPACITY;
    if (view.n_disks <= NSPP_MAX_DISKS)
        pst = plan_to(a, &view, a->leg_goal);
    if (pst != NSPP_OK)
        return 0;
    const nspp_path *q = &a->scratch_path;
    const float clear = a->def.robot.radius_px + a->def.planner.margin_px;
    for (int i = 0; i < q->n; i++) {
        const nspp_vec p0 = nspp_vec_of(q->p[i]);
        const nspp_vec p1 = nspp_vec_of(q->p[i + 1 < q->n ? i + 1 : i]);
        int best = 0;
        float best_t = 0.0f;
        for (int k = 0; k < a->peers.n; k++) {
            const nspp_peer_msg *p = peer_at(a, k);
            if (p->priority > own || p->state != NSPP_ROBOT_ARRIVED || peer_lost(a, k))
                continue;
            if (nspp_geom_dist_point_segment(p->pos, p0, p1) >= clear + peer_disk(a, k, 0.0f).r)
                continue;
            /* The first one along the segment. */
            const float t = (p->pos.x - p0.x) * (p1.x - p0.x) + (p->pos.y - p0.y) * (p1.y - p0.y);
            if (best == 0 || t < best_t) {
                best = p->priority;
                best_t = t;
            }
        }
        if (best != 0)
            return best;
    }
    return 0;
}

/* No route: name the parked peer that closes it, and never a parked one that does not
 * (an arrived robot waits for nothing, so for the chain rule naming it and naming nobody
 * are the same). */
static void blame_parked(nspp_agent *a)
{
    if (!a->def.park_aside)
        return;
    const int b = parked_blocker(a);
    if (b > 0) {
        a->waits_for = b;
        return;
    }
    const nspp_peer *p = a->waits_for > 0 ? nspp_agent_peer(a, a->waits_for) : NULL;
    if (p != NULL && p->msg.state == NSPP_ROBOT_ARRIVED)
        a->waits_for = 0;
}

/* A yielding robot whose back-off a parked peer closes names it (docs/agent.md#parked-robots):
 * in a door with a robot it yields to in front and a parked one behind, naming nobody left
 * all three standing for good (ros_office under F1). The nearest arrived peer within both
 * radii and the margin of the back-off's next point that it would close in on. */
static void blame_parked_behind(nspp_agent *a, float dt)
{
    if (!a->def.park_aside)
        return;
    const nspp_vec q = ahead_of(a, -AGENT_BACKOFF_SPEED * a->def.robot.speed_px_s * dt);
    int best = 0;
    float best_d = 0.0f;
    for (int k = 0; k < a->peers.n; k++) {
        const nspp_peer_msg *p = peer_at(a, k);
        if (p->state != NSPP_ROBOT_ARRIVED || peer_lost(a, k))
            continue;
        const float need = a->def.robot.radius_px + a->def.planner.margin_px + peer_disk(a, k, 0.0f).r;
        const float next = dist_v(q, p->pos);
        if (next < need && next < dist_v(a->pos, p->pos) && (best == 0 || next < best_d)) {
            best = p->priority;
            best_d = next;
        }
    }
    if (best != 0)
        a->waits_for = best;
}

static bool at_goal_parked(const nspp_agent *a)
{
    return a->aside == ASIDE_NONE || a->aside == ASIDE_SEARCH;
}

/* Stopped by its sector for a parked peer, the stall rule waits twice as long: the parked
 * peer steps aside after AGENT_ASIDE_AFTER_S, and a yield's back-off meanwhile only
 * takes this robot away from the way it will have. */
static float stall_limit(const nspp_agent *a)
{
    const nspp_peer *p = a->def.park_aside && a->waits_for > 0 ? nspp_agent_peer(a, a->waits_for) : NULL;
    return p != NULL && p->msg.state == NSPP_ROBOT_ARRIVED && !p->lost ? 2.0f * a->def.stall_s : a->def.stall_s;
}
#else
static bool park_rule(nspp_agent *a, float dt)
{
    (void)a;
    (void)dt;
    return false;
}

static void aside_leave(nspp_agent *a)
{
    (void)a;
}

static bool aside_pause(nspp_agent *a, float dt)
{
    (void)a;
    (void)dt;
    return false;
}

static bool aside_arrive(nspp_agent *a)
{
    (void)a;
    return false;
}

static nspp_agent_tis aside_bucket(const nspp_agent *a, nspp_agent_tis bucket)
{
    (void)a;
    return bucket;
}

static void blame_parked(nspp_agent *a)
{
    (void)a;
}

static void blame_parked_behind(nspp_agent *a, float dt)
{
    (void)a;
    (void)dt;
}

static bool at_goal_parked(const nspp_agent *a)
{
    (void)a;
    return true;
}

static float stall_limit(const nspp_agent *a)
{
    return a->def.stall_s;
}
#endif /* NSPP_AGENT_PARK_ASIDE */

/* No route this tick: wait in place (no spin, no drift) and replan next tick. A yielding
 * robot with no detour (a one-robot-wide aisle) backs off instead. */
static void no_route(nspp_agent *a, float dt, nspp_wheels *out)
{
    a->path.n = 0;
    a->mode = NSPP_CONTROL_STOP;
    a->waits_for = nearest_higher(a);
    blame_parked(a);
    nspp_robot_state s = NSPP_ROBOT_WAIT_ROUTE;
    if (a->yield_left_s > 0.0f && backoff_wheels(a, dt, out)) {
        s = NSPP_ROBOT_YIELDING;
        a->backoff_s += dt;
        /* Keep backing off while a peer it yields to has no route, is turning to leave, is
         * coming this way or is still near (its broadcast state and speed), up to
         * backoff_max_s per yield: stopping as soon as it gets a route lets this robot
         * drive straight back in and block it again. */
        const float reach = AGENT_YIELD_REACH * a->def.avoid.sector_h * a->def.robot.radius_px;
        for (int k = 0; k < a->peers.n; k++) {
            const nspp_peer_msg *b = peer_at(a, k);
            if (b->priority < a->def.robot.priority || !yield_sees(a, a->peers.order[k]) ||
                b->state == NSPP_ROBOT_ARRIVED || a->backoff_s >= a->def.backoff_max_s)
                continue;
            float bs, bc;
            nspp_sincosf(b->heading_rad, &bs, &bc);
            const float toward = b->v_px_s * ((a->pos.x - b->pos.x) * bc + (a->pos.y - b->pos.y) * bs);
            if (b->state == NSPP_ROBOT_WAIT_ROUTE || b->state == NSPP_ROBOT_ROTATING || toward > 0.0f ||
                dist_v(a->pos, b->pos) < reach)
                a->yield_left_s = nspp_maxf(a->yield_left_s, 2.0f * dt);
        }
    } else if (a->yield_left_s > 0.0f) {
        blame_parked_behind(a, dt);
    }
    set_state(a, s, dt);
    a->wheels = *out;
}

/* The lower peer k-th by priority is in this robot's sector or corridor (Eq. 6). */
static bool in_sector(const nspp_agent *a, int k)
{
    const nspp_avoid_agent self = avoid_self(a);
    const nspp_avoid_agent other = avoid_peer(a, k);
    return nspp_avoid_must_stop(&a->def.avoid, &self, &other, 1, NULL, NULL);
}

#if NSPP_AGENT_SPEED_SCALING
/* This robot as a moving disk: its pose and the law's forward speed along its heading. */
static nspp_avoid_motion own_motion(const nspp_agent *a, nspp_wheels w)
{
    float sn, cs;
    nspp_sincosf(a->heading_rad, &sn, &cs);
    const float v = 0.5f * (w.vr + w.vl);
    nspp_avoid_motion m;
    m.pos = a->pos;
    m.vel.x = v * cs;
    m.vel.y = v * sn;
    m.radius_px = a->def.robot.radius_px;
    return m;
}

/* The peer k-th by priority as a moving disk: its expected disk now (peer_disk) moving on
 * at its broadcast speed along its heading (a lost peer: standing, growing). */
static nspp_avoid_motion peer_motion(const nspp_agent *a, int k)
{
    const nspp_peer_msg *p = peer_at(a, k);
    const nspp_disk d = peer_disk(a, k, 0.0f);
    float sn, cs;
    nspp_sincosf(p->heading_rad, &sn, &cs);
    const float v = peer_lost(a, k) ? 0.0f : p->v_px_s;
    nspp_avoid_motion m;
    m.pos = d.c;
    m.vel.x = v * cs;
    m.vel.y = v * sn;
    m.radius_px = d.r;
    return m;
}

/* docs/paper.md#moving-priority: a lower peer can still give way unless it has arrived (it
 * stays where it is) or is lost (it follows no rule this robot can see). One that waits now
 * replans every tick around this robot, and the contact horizon still stops this robot
 * clear_px short of it. */
static bool gives_way(const nspp_agent *a, int k)
{
    return !peer_lost(a, k) && peer_at(a, k)->state != NSPP_ROBOT_ARRIVED;
}

/* docs/paper.md#speed-scaling. The largest fraction of the law's speed (in steps of
 * 1 / NSPP_AVOID_SPEED_STEPS) such that, over the horizons of avoid.h,
 *  - no higher peer's predicted disk is entered (predict_s, clear_px): the lower robot
 *    slows down for where the higher ones will be;
 *  - no lower peer in the sector or corridor is closed in on (predict_s; the paper's stop,
 *    relaxed to following a robot that drives away), except under moving priority a lower
 *    peer that can still give way, whose predicted disk only must not be entered over the
 *    short contact_s (it is the one that gives way). Once a lower peer is found unable to
 *    give way, it is held to the path rule for hold_s (no stop/go chatter on its state).
 * Returns the priority of the nearest lower peer in the sector when no fraction passes and
 * one is there (a sector wait), minus the nearest higher peer's when only higher peers
 * block (giving way), 0 when *scale > 0 (1: full speed). */
static int sector_rule(nspp_agent *a, nspp_wheels w, float dt, float *scale)
{
    const nspp_avoid_def *ad = &a->def.avoid;
    const int own = a->def.robot.priority;
    /* Near movers a peer's motion is not its broadcast one (it may drive out of a mover's
     * way at any tick, docs/faults.md#movers): stop/go and path priority there. */
    const bool stop_go = ad->paper_strict || !ad->speed_scaling || a->n_movers > 0;
    const bool moving = ad->priority_mode == NSPP_PRIORITY_MOVING && !stop_go;
    if (a->hold_left_s > 0.0f)
        a->hold_left_s = nspp_maxf(0.0f, a->hold_left_s - dt);
    if (a->hold_left_s <= 0.0f)
        a->hold_prio = 0;
    const nspp_avoid_motion me = own_motion(a, w);
    /* The constraints: one per peer that matters, two per lower peer in the sector, with
     * their horizons and gaps. */
    nspp_avoid_motion o[2 * NSPP_MAX_ROBOTS];
    float horizon[2 * NSPP_MAX_ROBOTS], clear[2 * NSPP_MAX_ROBOTS];
    int n = 0, cause = 0;
    float cause_d = 0.0f;
    for (int k = 0; k < a->peers.n; k++) {
        const nspp_peer_msg *p = peer_at(a, k);
        if (p->priority < own) {
            if (stop_go)
                continue;
            if (follows(a, k)) {
                /* Followed: AGENT_FOLLOW_GAP_PX behind where it goes over predict_s, and
                 * (it may stop at once) clear_px out of where it is over two ticks. */
                o[n] = peer_motion(a, k);
                o[n].vel.x = o[n].vel.y = 0.0f;
                horizon[n] = 2.0f * dt;
                clear[n] = ad->clear_px;
                n++;
                horizon[n] = ad->predict_s;
                clear[n] = AGENT_FOLLOW_GAP_PX;
            } else if (ad->give_way_s > 0.0f) {
                horizon[n] = ad->give_way_s;
                clear[n] = ad->clear_px;
            } else if (!lookahead_guard(a, dt, &horizon[n], &clear[n])) {
                continue;
            }
        } else {
            if (!in_sector(a, k))
                continue;
            const float d = dist_v(a->pos, p->pos);
            if (cause == 0 || d < cause_d) {
                cause = p->priority;
                cause_d = d;
            }
            if (stop_go)
                continue;
            const bool held = a->hold_prio == p->priority;
            if (moving && !held && gives_way(a, k)) {
                horizon[n] = ad->contact_s;
                clear[n] = ad->clear_px;
            } else {
                if (moving && !held) {
                    a->hold_prio = p->priority;
                    a->hold_left_s = ad->hold_s;
                }
                horizon[n] = ad->predict_s;
                clear[n] = INFINITY;
            }
            /* The lower peer may also stop (or turn) at once: this robot reacts a tick
             * later, so the next two ticks must keep clear_px to where it is now. */
            o[n] = peer_motion(a, k);
            o[n].vel.x = o[n].vel.y = 0.0f;
            horizon[n + 1] = horizon[n];
            clear[n + 1] = clear[n];
            horizon[n] = 2.0f * dt;
            clear[n] = ad->clear_px;
            n++;
        }
        o[n++] = peer_motion(a, k);
    }
    if (stop_go) {
        *scale = cause > 0 ? 0.0f : 1.0f;
        return cause;
    }
    /* The fastest fraction that passes every constraint; when none does (a peer closes in
     * whatever this robot does), the one that gets least deep into a predicted disk. */
    float best_s = 0.0f, best_m = -INFINITY;
    for (int step = NSPP_AVOID_SPEED_STEPS; step >= 0; step--) {
        const float s = (float)step / (float)NSPP_AVOID_SPEED_STEPS;
        float worst = INFINITY;
        for (int j = 0; j < n; j++)
            worst = nspp_minf(worst, nspp_avoid_speed_margin(&me, s, &o[j], horizon[j], clear[j]));
        if (worst >= -NSPP_AVOID_CLOSE_EPS_PX) {
            best_s = s;
            break;
        }
        if (worst > best_m + NSPP_AVOID_CLOSE_EPS_PX) {
            best_m = worst;
            best_s = s;
        }
    }
    *scale = best_s;
    if (best_s > 0.0f)
        return 0;
    return cause > 0 ? cause : -nearest_higher(a);
}
#else
/* Stop/go only: the nearest lower peer in the sector or corridor, 0 for none. */
static int sector_rule(nspp_agent *a, nspp_wheels w, float dt, float *scale)
{
    (void)w;
    (void)dt;
    int cause = 0;
    float cause_d = 0.0f;
    for (int k = 0; k < a->peers.n; k++) {
        const nspp_peer_msg *p = peer_at(a, k);
        if (p->priority < a->def.robot.priority || !in_sector(a, k))
            continue;
        const float d = dist_v(a->pos, p->pos);
        if (cause == 0 || d < cause_d) {
            cause = p->priority;
            cause_d = d;
        }
    }
    *scale = 1.0f;
    return cause;
}
#endif

#if NSPP_AGENT_FULL_RETRY && NSPP_MAX_WINDOW_SITES > 0
/* docs/paper.md#full-diagram-retry. While full_wait_s lasts the plan stays in its window
 * (the splice, the leg's window): no route there is no route this tick. */
static void full_retry_begin(nspp_agent *a)
{
    nspp_planner_full_fallback(&a->planner, !(a->full_wait_s > 0.0f));
}

/* After the plan: a route ends the wait (the next plan falls back as before); a full
 * diagram without a route starts one of full_retry_s; else the wait runs down by dt. */
static void full_retry_end(nspp_agent *a, nspp_status st, float dt)
{
    const nspp_planner_stats *ps = nspp_planner_stats_get(&a->planner);
    nspp_planner_full_fallback(&a->planner, true);
    if (st == NSPP_OK)
        a->full_wait_s = 0.0f;
    else if (st == NSPP_ERR_NO_PATH && ps->fell_back)
        a->full_wait_s = a->def.full_retry_s;
    else if (a->full_wait_s > 0.0f)
        a->full_wait_s -= dt;
}
#else
static void full_retry_begin(nspp_agent *a)
{
    (void)a;
}

static void full_retry_end(nspp_agent *a, nspp_status st, float dt)
{
    (void)a;
    (void)st;
    (void)dt;
}
#endif

#if NSPP_AGENT_STUCK_WINDOW && NSPP_ROADMAP_MAX_NODES > 0
/* docs/paper.md#stuck-leg-window. No closer to the goal for twice stall_s on a long leg
 * whose goal lies within two windows on each axis: this tick's plans are made in the
 * leg's window (its box in view), not spliced. The box is at most five windows wide, so
 * the rule costs a bounded plan, and it ends with the first progress. */
static void stuck_begin(nspp_agent *a)
{
    const float w = a->def.planner.window_px;
    const nspp_vec d = {a->leg_goal.x - a->pos.x, a->leg_goal.y - a->pos.y};
    const bool stuck = w > 0.0f && a->state != NSPP_ROBOT_ARRIVED && a->noprog_s >= 2.0f * a->def.stall_s &&
                       fabsf(d.x) <= 2.0f * w && fabsf(d.y) <= 2.0f * w;
    nspp_planner_splice(&a->planner, !stuck);
}

static void stuck_end(nspp_agent *a)
{
    nspp_planner_splice(&a->planner, true);
}
#else
static void stuck_begin(nspp_agent *a)
{
    (void)a;
}

static void stuck_end(nspp_agent *a)
{
    (void)a;
}
#endif

static nspp_status drive(nspp_agent *a, float dt, nspp_wheels *out)
{
    out->vl = out->vr = 0.0f;
    a->waits_for = 0;
    if (a->state == NSPP_ROBOT_ARRIVED) {
        /* Parked: it stays, unless a waiting peer names it (docs/agent.md#parked-robots). */
        if (!park_rule(a, dt)) {
            if (!at_goal_parked(a))
                TIS_ADD(a, NSPP_TIS_ASIDE, dt);
            a->wheels = *out;
            return NSPP_OK;
        }
        aside_leave(a);
    }
    if (aside_pause(a, dt)) {
        a->wheels = *out;
        return NSPP_OK;
    }

    /* Leg bookkeeping: arrival, then the return leg of a round trip (§4.1). */
    if (dist_v(a->pos, a->leg_goal) <= a->def.arrive_tol_px) {
        if (aside_arrive(a)) {
            /* At a spot aside, or back at its goal: parked again, no leg counted. */
            a->path.n = 0;
            a->state = NSPP_ROBOT_ARRIVED;
            a->mode = NSPP_CONTROL_STOP;
            a->wheels = *out;
            a->yield_left_s = 0.0f;
            return NSPP_OK;
        }
        a->legs_done++;
        a->path.n = 0;
        if (a->legs_done >= a->legs_total) {
            a->state = NSPP_ROBOT_ARRIVED;
            a->mode = NSPP_CONTROL_STOP;
            a->wheels = *out;
            a->yield_left_s = 0.0f;
            return NSPP_OK;
        }
        const nspp_vec from = a->leg_goal;
        a->leg_goal = a->leg_start;
        a->leg_start = from;
        a->best_rho = dist_v(a->pos, a->leg_goal);
        a->noprog_s = 0.0f;
        nspp_livelock_reset(&a->livelock);
    }

    /* Plan in this robot's own view (§3.1), hysteresis against its previous plan. */
    nspp_view view;
    view.n_disks = build_view(a, a->disks, NSPP_MAX_DISKS);
    view.disks = a->disks;
    view.prev = a->path.n > 0 ? &a->path : NULL;
    nspp_status st = NSPP_ERR_CAPACITY;
    if (view.n_disks <= NSPP_MAX_DISKS) {
        full_retry_begin(a);
#if NSPP_AGENT_PARK_ASIDE
        st = plan_to(a, &view, a->leg_goal);
#else /* the call itself: a wrapper costs the paper image bytes */
        st = nspp_planner_plan(&a->planner, &view, round_pt(a->pos), round_pt(a->leg_goal), &a->scratch_path);
#endif
    }
    full_retry_end(a, st, dt);
    a->plan_status = st;
    if (st != NSPP_OK || a->scratch_path.n < 1) {
        no_route(a, dt, out);
        return st == NSPP_ERR_CAPACITY ? st : NSPP_OK;
    }
    a->path = a->scratch_path;

    /* Wheel-speed law towards the next path point (§3.3). */
    const nspp_vec target = steer_target(a);
    nspp_wheels w;
    a->mode = wheel_law(a, target, dt, &w);

    /* Sector avoidance (§3.4, Eq. 6) against every lower peer, arrived ones included; a
     * yielding robot and one in a mover's lane keep to the contact guard. */
    int cause = 0;
    float scale = 1.0f;
    if (a->yield_left_s > 0.0f || in_mover_lane(a))
        cause = guard_cause(a, w, dt);
    else
        cause = sector_rule(a, w, dt, &scale);
    a->speed_scale = scale;
    /* A turn in place cannot hit anything: by default only translation waits. */
    const bool turning = a->mode == NSPP_CONTROL_ROTATE && !a->def.paper_strict;
#if NSPP_AGENT_SPEED_SCALING
    if (cause < 0 && !turning) {
        /* Speed scaling found no safe speed against a higher robot: stand and give way. */
        a->waits_for = -cause;
        a->mode = NSPP_CONTROL_STOP;
        set_state_as(a, NSPP_ROBOT_DRIVING, NSPP_TIS_GIVE_WAY, dt);
        a->wheels = *out;
        return NSPP_OK;
    }
    if (scale < 1.0f && !turning) {
        w.vl *= scale;
        w.vr *= scale;
    }
#endif
    if (cause > 0 && !turning) {
        a->waits_for = cause;
        a->mode = NSPP_CONTROL_STOP;
        set_state(a, NSPP_ROBOT_WAIT_SECTOR, dt);
        a->wheels = *out;
        return NSPP_OK;
    }
    const int guard_by = guard_blocker(a, w, dt);
    if (guard_by != 0) {
#if NSPP_AGENT_ROUTE_YIELD
        /* docs/paper.md#route-yield: a stop for a peer's disk names that peer, so the
         * chain rule sees the cycle it closes with a peer that has no route. */
        if (guard_by > 0 && route_yield_on(a))
            a->waits_for = guard_by;
#endif
        if (!a->guarding)
            a->guard_stops++;
        a->guarding = true;
        a->mode = NSPP_CONTROL_STOP;
        set_state_as(a, NSPP_ROBOT_WAIT_SECTOR, NSPP_TIS_GUARD, dt);
        a->wheels = *out;
        return NSPP_OK;
    }
    if (lane_gate_blocks(a, w, dt)) {
        /* Wait at a mover lane's edge (docs/faults.md#mover-lanes): no route this tick. */
        a->mode = NSPP_CONTROL_STOP;
        set_state(a, NSPP_ROBOT_WAIT_ROUTE, dt);
        a->wheels = *out;
        return NSPP_OK;
    }
    guard_passed(a);
    *out = w;
    a->wheels = w;
    if (a->yield_left_s > 0.0f)
        set_state(a, NSPP_ROBOT_YIELDING, dt);
    else
        set_state(a, a->mode == NSPP_CONTROL_ROTATE ? NSPP_ROBOT_ROTATING : NSPP_ROBOT_DRIVING, dt);
    return NSPP_OK;
}

/* ------------------------------------------------------------------ waiting chains */

/* The lower peers near the robot (within AGENT_YIELD_REACH sector radii) when it starts
 * to yield. */
static void latch_yield_set(nspp_agent *a)
{
    const float reach = AGENT_YIELD_REACH * a->def.avoid.sector_h * a->def.robot.radius_px;
    nspp_robot_set_clear(&a->yield_to);
    for (int s = 0; s < a->peers.n; s++) {
        const nspp_peer_msg *p = &a->peers.peers[s].msg;
        if (p->priority > a->def.robot.priority && dist_v(a->step_pos, p->pos) < reach)
            nspp_robot_set_add(&a->yield_to, s);
    }
}

/* What robot `prio` waits for: its own field, or a peer's broadcast; -1 when unknown. */
static int waits_of(const nspp_agent *a, int prio)
{
    if (prio == a->def.robot.priority)
        return a->waits_for;
    const int s = peer_slot(&a->peers, prio);
    return s >= 0 ? a->peers.peers[s].msg.waits_for : -1;
}

#if NSPP_AGENT_ROUTE_YIELD
/* docs/paper.md#route-yield. A higher peer (not lost, not yielding) stands stopped on its
 * sector or guard naming this robot while this robot has no route: they wait on each
 * other, and under a wide pose error or an old message neither moves first (each one's
 * disk, grown by what it could have moved, closes the other's way). */
static bool held_by_higher(const nspp_agent *a)
{
    const int own = a->def.robot.priority;
    for (int k = 0; k < a->peers.n; k++) {
        const nspp_peer_msg *p = peer_at(a, k);
        if (p->priority > own)
            break;
        if (p->waits_for == own && p->state == NSPP_ROBOT_WAIT_SECTOR && !p->yielding && !peer_lost(a, k))
            return true;
    }
    return false;
}

/* The lower peer this robot waits on backs off for it (yielding, and moving: state
 * YIELDING): no yield of its own meanwhile, or both back away and the way stays shut.
 * Once its back-off stands (a dead end behind it) this robot's stall rule applies again. */
static bool waited_on_yields(const nspp_agent *a)
{
    const nspp_peer *p = a->waits_for > a->def.robot.priority ? nspp_agent_peer(a, a->waits_for) : NULL;
    return route_yield_on(a) && p != NULL && !p->lost && p->msg.yielding && p->msg.state == NSPP_ROBOT_YIELDING;
}
#else
static bool held_by_higher(const nspp_agent *a)
{
    (void)a;
    return false;
}

static bool waited_on_yields(const nspp_agent *a)
{
    (void)a;
    return false;
}
#endif

/* docs/paper.md#waiting-chains, decentralised. A wait-for graph with one edge per waiting
 * robot (sector: to the lower robot in its sector; route: to the nearest higher robot),
 * read from the peers' broadcast waits_for. Sector edges go to lower robots and route
 * edges to higher ones, so every cycle holds a sector wait. Rule (bounded,
 * deterministic, evaluated the same way by every robot whose table agrees): the highest
 * robot waiting on its sector in a cycle that persisted cycle_s, or any sector-waiting
 * robot that made no progress for stall_s, yields for yield_s: it plans around the near
 * lower robots and its sector shrinks to a contact guard. When tables disagree several
 * robots may yield at once; a yield never drives into a lower robot (the guard) and
 * the higher robots still plan around it, so that stays safe. */
static void chains(nspp_agent *a)
{
    const float dt = a->last_dt_s;
    if (a->state != NSPP_ROBOT_ARRIVED) {
        const float rho = dist_v(a->step_pos, a->leg_goal);
        const bool progressed = rho < a->best_rho - a->def.progress_px;
        if (progressed) {
            a->best_rho = rho;
            a->noprog_s = 0.0f;
            a->route_yielded = false;
        } else {
            a->noprog_s += dt;
        }
        if (a->def.resolve_chains)
            nspp_livelock_tick(&a->livelock, &a->def.livelock, progressed, dt);
        if (a->yield_left_s > 0.0f)
            a->yield_left_s = nspp_maxf(0.0f, a->yield_left_s - dt);
    }
    if (!a->def.resolve_chains)
        return;

    /* Follow the wait-for edges from this robot at most (robots) steps. */
    const int own = a->def.robot.priority;
    const int n = a->peers.n + 1;
    bool cycle = false;
    int v = a->waits_for;
    for (int steps = 0; v > 0 && steps < n; steps++) {
        if (v == own) {
            cycle = true;
            break;
        }
        v = waits_of(a, v);
    }
    a->cycle_time_s = cycle ? a->cycle_time_s + dt : 0.0f;

    if (a->yield_left_s > 0.0f)
        return;
    /* No route, held by a higher robot that waits on it: the lower one backs off first
     * (docs/paper.md#route-yield). */
    const bool route_go = route_yield_on(a) && a->state == NSPP_ROBOT_WAIT_ROUTE && !a->route_yielded &&
                          a->noprog_s >= a->def.stall_s && held_by_higher(a);
    if (!route_go && (a->state != NSPP_ROBOT_WAIT_SECTOR || waited_on_yields(a)))
        return;
    bool go = route_go || a->noprog_s >= stall_limit(a);
    if (!go && a->cycle_time_s >= a->def.cycle_s && a->cycle_time_s > 0.0f) {
        /* Highest sector waiter on its cycle: no higher robot on the cycle waits on its sector. */
        go = true;
        v = a->waits_for;
        for (int steps = 0; v > 0 && v != own && steps < n; steps++) {
            const nspp_peer *p = nspp_agent_peer(a, v);
            if (p == NULL)
                break;
            if (v < own && p->msg.state == NSPP_ROBOT_WAIT_SECTOR) {
                go = false;
                break;
            }
            v = p->msg.waits_for;
        }
    }
    if (go) {
        /* Once per wait: a back-off that did not open the way leaves the next yield to the
         * higher robot (its stall rule). */
        if (route_go)
            a->route_yielded = true;
        /* Repeated yields without progress (a live-lock): longer ones, livelock.h. */
        a->yield_left_s = a->def.yield_s * nspp_livelock_yield_scale(&a->livelock);
        latch_yield_set(a);
        a->backoff_s = 0.0f;
        a->yields++;
        a->noprog_s = 0.0f;
        a->cycle_time_s = 0.0f;
    }
}

void nspp_agent_resolve_chains(nspp_agent *a)
{
    NSPP_ASSERT(a != NULL);
    if (!a->chains_due)
        return;
    a->chains_due = false;
    chains(a);
}

nspp_status nspp_agent_step(nspp_agent *a, const nspp_agent_input *in, nspp_wheels *out)
{
    NSPP_ASSERT(a != NULL);
    NSPP_ASSERT(in != NULL);
    NSPP_ASSERT(out != NULL);
    out->vl = out->vr = 0.0f;
    if (!(in->dt_s > 0.0f) || !finite_f(in->dt_s) || !finite_f(in->time_s) || !finite_f(in->pos.x) ||
        !finite_f(in->pos.y) || !finite_f(in->heading_rad) || in->n_movers < 0 ||
        (in->n_movers > 0 && in->movers == NULL))
        return NSPP_ERR_INVALID;
    if (in->n_movers > NSPP_MAX_MOVERS)
        return NSPP_ERR_CAPACITY;
    for (int k = 0; k < in->n_movers; k++) {
        const nspp_agent_mover *m = &in->movers[k];
        if (!finite_f(m->pos.x) || !finite_f(m->pos.y) || !finite_f(m->vel.x) || !finite_f(m->vel.y) ||
            !(m->radius_px > 0.0f) || !finite_f(m->radius_px))
            return NSPP_ERR_INVALID;
    }
    nspp_agent_resolve_chains(a);

    a->time_s = in->time_s;
    a->pos = in->pos;
    a->heading_rad = nspp_control_wrap_angle(in->heading_rad);
    predict_own(a);
    smooth_own(a);
    a->step_pos = a->pos;
    mark_lost(a);
    a->n_movers = in->n_movers;
    for (int k = 0; k < in->n_movers; k++)
        a->movers[k] = in->movers[k];
    noise_hysteresis(a);
    stuck_begin(a);
    const nspp_status st = drive(a, in->dt_s, out);
    stuck_end(a);
    if (mover_escape(a, in->dt_s, out))
        a->wheels = *out;
    a->last_dt_s = in->dt_s;
    remember_wheels(a, out, in->dt_s);
    a->chains_due = true;
    return st;
}

nspp_status nspp_agent_set_pose(nspp_agent *a, nspp_vec pos, float heading_rad, float time_s)
{
    NSPP_ASSERT(a != NULL);
    if (!finite_f(pos.x) || !finite_f(pos.y) || !finite_f(heading_rad) || !finite_f(time_s))
        return NSPP_ERR_INVALID;
    a->pos = pos;
    a->heading_rad = nspp_control_wrap_angle(heading_rad);
    a->time_s = time_s;
    return NSPP_OK;
}

void nspp_agent_message(const nspp_agent *a, nspp_peer_msg *m)
{
    NSPP_ASSERT(a != NULL);
    NSPP_ASSERT(m != NULL);
    m->priority = a->def.robot.priority;
    m->stamp_s = nspp_maxf(0.0f, nspp_minf(NSPP_MSG_MAX_STAMP_S, a->time_s));
    m->pos = a->pos;
    m->heading_rad = a->heading_rad;
    m->v_px_s = 0.5f * (a->wheels.vr + a->wheels.vl);
    m->w_rad_s = (a->wheels.vr - a->wheels.vl) / (2.0f * a->half_axle_px);
    m->radius_px = a->def.robot.radius_px;
    m->state = a->state;
    m->yielding = a->yield_left_s > 0.0f;
    m->waits_for = a->waits_for;
    m->legs_done = a->legs_done;
    m->yield_left_s = nspp_minf(NSPP_MSG_MAX_YIELD_S, a->yield_left_s);
}

bool nspp_agent_done(const nspp_agent *a)
{
    NSPP_ASSERT(a != NULL);
    return a->state == NSPP_ROBOT_ARRIVED && at_goal_parked(a);
}
