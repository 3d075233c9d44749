/* One robot's NSPP controller (see include/nspp/agent.h, docs/agent.md). This file holds
 * the def, init, the peer table, the step's bookkeeping and the public entry points; the
 * rules live in its parts, included below in this order as one translation unit (calls
 * between them stay static calls the compiler can inline):
 *   agent/faults.c   peer prediction, lost peers, the safety guard, own pose, mover lanes
 *   agent/horizon.c  look-ahead, bounded views, following, the view a plan sees
 *   agent/park.c     parked robots that step aside
 *   agent/drive.c    no route, the sector rule, the full-diagram retry, stuck, drive()
 *   agent/chains.c   waiting chains and yields */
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

#include "agent/faults.c"
#include "agent/horizon.c"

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

#include "agent/park.c"
#include "agent/drive.c"
#include "agent/chains.c"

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
