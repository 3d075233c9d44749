/* All robots, one control tick (see include/nspp/fleet.h, README.md "The library"). */
#include <math.h>
#include <string.h>

#include <nspp/fleet.h>
#include <nspp/geom.h>

#include "nspp_math.h"

/* Gap between bodies, px, a yielding robot must not close to (below the planner margin). */
#define FLEET_GUARD_GAP_PX 1.0f
_Static_assert(NSPP_MAX_ROBOTS <= 64, "a yield keeps a 64-bit set of the robots it yields to");

/* Reverse speed of a back-off, as a fraction of the robot's speed. */
#define FLEET_BACKOFF_SPEED 0.5f
/* Lower robots within this many sector radii join a yielding robot's view. */
#define FLEET_YIELD_REACH 2.0f

static bool finite_f(float x)
{
    return x == x && fabsf(x) < 1e30f;
}

const char *nspp_robot_state_str(nspp_robot_state s)
{
    switch (s) {
    case NSPP_ROBOT_DRIVING: return "driving";
    case NSPP_ROBOT_ROTATING: return "rotating";
    case NSPP_ROBOT_WAIT_SECTOR: return "wait-sector";
    case NSPP_ROBOT_WAIT_ROUTE: return "wait-route";
    case NSPP_ROBOT_YIELDING: return "yielding";
    case NSPP_ROBOT_ARRIVED: return "arrived";
    }
    return "unknown";
}

nspp_fleet_def nspp_fleet_def_default(void)
{
    nspp_fleet_def d;
    d.map = NULL;
    d.robots = NULL;
    d.n_robots = 0;
    d.movers = NULL;
    d.n_movers = 0;
    d.planner = nspp_planner_def_default();
    d.control = nspp_control_def_default();
    d.avoid = nspp_avoid_def_default();
    d.arrive_tol_px = 2.0f;
    d.waypoint_tol_px = 1.0f;
    d.resolve_chains = true;
    d.stall_s = 3.0f;
    d.cycle_s = 0.5f;
    d.yield_s = 3.0f;
    d.progress_px = 4.0f;
    d.mover_lookahead_s = 0.5f;
    d.backoff_max_s = 8.0f;
    d.paper_strict = false;
    return d;
}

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

/* ------------------------------------------------------------------ movers */

static float mover_length(const nspp_mover_def *d)
{
    float len = 0.0f;
    for (int k = 1; k < d->n; k++)
        len += dist_v(nspp_vec_of(d->path[k - 1]), nspp_vec_of(d->path[k]));
    return len;
}

static nspp_vec mover_at(const nspp_mover_def *d, float s)
{
    for (int k = 1; k < d->n; k++) {
        const nspp_vec a = nspp_vec_of(d->path[k - 1]), b = nspp_vec_of(d->path[k]);
        const float seg = dist_v(a, b);
        if (s <= seg || k == d->n - 1) {
            const float t = seg > 0.0f ? nspp_minf(1.0f, nspp_maxf(0.0f, s / seg)) : 0.0f;
            nspp_vec p;
            p.x = a.x + t * (b.x - a.x);
            p.y = a.y + t * (b.y - a.y);
            return p;
        }
        s -= seg;
    }
    return nspp_vec_of(d->path[0]);
}

/* Walk the polyline back and forth: reflect at both ends. */
static void mover_advance(nspp_mover *m, float dt)
{
    if (m->length_px <= 0.0f || m->def.speed_px_s <= 0.0f)
        return;
    float s = m->s_px + m->dir * m->def.speed_px_s * dt;
    for (int guard = 0; guard < 64 && (s < 0.0f || s > m->length_px); guard++) {
        if (s > m->length_px) {
            s = 2.0f * m->length_px - s;
            m->dir = -1.0f;
        } else {
            s = -s;
            m->dir = 1.0f;
        }
    }
    m->s_px = nspp_minf(m->length_px, nspp_maxf(0.0f, s));
    m->pos = mover_at(&m->def, m->s_px);
}

/* ------------------------------------------------------------------ init */

static nspp_status validate_def(const nspp_fleet_def *def)
{
    if (def->map == NULL)
        return NSPP_ERR_INVALID;
    if (def->n_robots < 0 || def->n_movers < 0)
        return NSPP_ERR_INVALID;
    if (def->n_robots > NSPP_MAX_ROBOTS || def->n_movers > NSPP_MAX_MOVERS)
        return NSPP_ERR_CAPACITY;
    if ((def->n_robots > 0 && def->robots == NULL) || (def->n_movers > 0 && def->movers == NULL))
        return NSPP_ERR_INVALID;
    if (def->map->n_obstacles > NSPP_MAX_OBSTACLES)
        return NSPP_ERR_CAPACITY;
    if (def->map->n_obstacles < 0 || (def->map->n_obstacles > 0 && def->map->obstacles == NULL))
        return NSPP_ERR_INVALID;
    if (def->map->bounds.x0 >= def->map->bounds.x1 || def->map->bounds.y0 >= def->map->bounds.y1)
        return NSPP_ERR_INVALID;
    for (int k = 0; k < def->map->n_obstacles; k++) {
        const nspp_status st = nspp_geom_polygon_validate(def->map->obstacles[k].v, def->map->obstacles[k].n);
        if (st != NSPP_OK)
            return st == NSPP_ERR_CAPACITY ? st : NSPP_ERR_INVALID;
    }
    if (nspp_avoid_def_validate(&def->avoid) != NSPP_OK)
        return NSPP_ERR_INVALID;
    if (!(def->arrive_tol_px > 0.0f && def->arrive_tol_px < 1e6f) ||
        !(def->waypoint_tol_px >= 0.0f && def->waypoint_tol_px < 1e6f) || !(def->stall_s > 0.0f) ||
        !(def->cycle_s >= 0.0f) || !(def->yield_s > 0.0f) || !(def->progress_px >= 0.0f) ||
        !(def->mover_lookahead_s >= 0.0f && def->mover_lookahead_s < 1e6f) || !(def->backoff_max_s >= 0.0f))
        return NSPP_ERR_INVALID;
    for (int k = 0; k < def->n_movers; k++) {
        const nspp_mover_def *m = &def->movers[k];
        if (m->n > NSPP_MAX_MOVER_POINTS)
            return NSPP_ERR_CAPACITY;
        if (m->n < 1 || m->path == NULL || !(m->radius_px > 0.0f) || !finite_f(m->radius_px) ||
            !(m->speed_px_s >= 0.0f) || !finite_f(m->speed_px_s))
            return NSPP_ERR_INVALID;
    }
    for (int i = 0; i < def->n_robots; i++) {
        const nspp_robot_def *r = &def->robots[i];
        if (r->priority < 1 || !(r->radius_px > 0.0f) || !finite_f(r->radius_px) || !(r->speed_px_s > 0.0f) ||
            !finite_f(r->speed_px_s) || !finite_f(r->heading_rad) || r->round_trips < 0 ||
            !finite_f(r->half_axle_px))
            return NSPP_ERR_INVALID;
        for (int j = 0; j < i; j++)
            if (def->robots[j].priority == r->priority)
                return NSPP_ERR_INVALID;
        if (!place_ok(def->map, r->start, r->radius_px) || !place_ok(def->map, r->goal, r->radius_px))
            return NSPP_ERR_INVALID;
    }
    return NSPP_OK;
}

nspp_status nspp_fleet_init(nspp_fleet *f, const nspp_fleet_def *def)
{
    NSPP_ASSERT(f != NULL);
    NSPP_ASSERT(def != NULL);
    const nspp_status vs = validate_def(def);
    if (vs != NSPP_OK)
        return vs;
    f->def = *def;
    if (def->paper_strict) {
        f->def.control.paper_strict = true;
        f->def.avoid.paper_strict = true;
        f->def.resolve_chains = false;
        f->def.mover_lookahead_s = 0.0f;
    }
    f->time_s = 0.0f;
    f->ticks = 0;
    f->n = def->n_robots;
    f->n_movers = def->n_movers;
    f->n_planners = 0;

    /* Robots sorted by priority (insertion sort: n is small and it is stable). */
    for (int i = 0; i < f->n; i++) {
        const nspp_robot_def *r = &def->robots[i];
        int at = i;
        while (at > 0 && f->robots[at - 1].def.priority > r->priority) {
            f->robots[at] = f->robots[at - 1];
            at--;
        }
        nspp_robot *rb = &f->robots[at];
        /* Counters, times, wheels, the yield mask and the empty path start at zero. */
        memset(rb, 0, sizeof *rb);
        rb->def = *r;
        rb->pos = r->start;
        rb->heading_rad = nspp_control_wrap_angle(r->heading_rad);
        rb->state = NSPP_ROBOT_ROTATING;
        rb->legs_total = r->round_trips > 0 ? 2 * r->round_trips : 1;
        rb->leg_start = r->start;
        rb->leg_goal = r->goal;
        rb->mode = NSPP_CONTROL_STOP;
        rb->wait_on = -1;
        rb->plan_status = NSPP_OK;
        rb->half_axle_px = r->half_axle_px > 0.0f ? r->half_axle_px : r->radius_px;
        rb->planner = -1;
        rb->best_rho = dist_v(r->start, r->goal);
    }

    /* One planner per distinct radius. */
    for (int i = 0; i < f->n; i++) {
        nspp_robot *rb = &f->robots[i];
        int k = 0;
        while (k < f->n_planners && f->planner_radius[k] != rb->def.radius_px)
            k++;
        if (k == f->n_planners) {
            if (f->n_planners == NSPP_MAX_RADII)
                return NSPP_ERR_CAPACITY;
            nspp_planner_def pd = f->def.planner;
            pd.radius_px = rb->def.radius_px;
            const nspp_status ps = nspp_planner_init(&f->planners[k], &pd, def->map);
            if (ps != NSPP_OK)
                return ps;
            f->planner_radius[k] = rb->def.radius_px;
            f->n_planners++;
        }
        rb->planner = k;
    }

    for (int k = 0; k < f->n_movers; k++) {
        nspp_mover *m = &f->movers[k];
        m->def = def->movers[k];
        m->length_px = mover_length(&m->def);
        m->s_px = 0.0f;
        m->dir = 1.0f;
        m->pos = nspp_vec_of(m->def.path[0]);
    }
    return NSPP_OK;
}

/* ------------------------------------------------------------------ views */

static nspp_disk disk_of(nspp_vec c, float r)
{
    nspp_disk d;
    d.c = c;
    d.r = r;
    return d;
}

/* Lower robot j is in yielding robot i's view: latched when the yield starts. */
static bool yield_sees(const nspp_fleet *f, int i, int j)
{
    const nspp_robot *a = &f->robots[i];
    return a->yield_left_s > 0.0f && ((a->yield_mask >> j) & 1u) != 0;
}

/* The lower robots near i (within FLEET_YIELD_REACH sector radii) when it starts to yield. */
static uint64_t yield_set(const nspp_fleet *f, int i)
{
    const nspp_robot *a = &f->robots[i];
    const float reach = FLEET_YIELD_REACH * f->def.avoid.sector_h * a->def.radius_px;
    uint64_t m = 0;
    for (int j = i + 1; j < f->n; j++)
        if (dist_v(a->pos, f->robots[j].pos) < reach)
            m |= (uint64_t)1 << j;
    return m;
}

/* Paper §3.1, Fig. 4: movers, then every higher robot, then (yield) near lower robots. */
static int build_view(const nspp_fleet *f, int i, nspp_disk *disks, int max)
{
    int n = 0;
    /* A mover is scripted, so where it goes next is known: cover its sweep over the
     * lookahead with one disk centred half-way, grown by half the travel. Planning
     * around its present disk alone lets a robot cut in front of it. */
    const float h = f->def.mover_lookahead_s;
    for (int k = 0; k < f->n_movers; k++, n++) {
        if (n >= max)
            continue;
        nspp_mover ahead = f->movers[k];
        mover_advance(&ahead, 0.5f * h);
        const float grow = ahead.length_px > 0.0f ? 0.5f * h * ahead.def.speed_px_s : 0.0f;
        disks[n] = disk_of(ahead.pos, ahead.def.radius_px + grow);
    }
    for (int j = 0; j < f->n; j++) {
        if (j == i || (j > i && !yield_sees(f, i, j)))
            continue;
        if (n < max)
            disks[n] = disk_of(f->robots[j].pos, f->robots[j].def.radius_px);
        n++;
    }
    return n;
}

/* ------------------------------------------------------------------ step */

static nspp_avoid_agent agent_of(const nspp_robot *r)
{
    nspp_avoid_agent a;
    a.pos = r->pos;
    a.heading_rad = r->heading_rad;
    a.radius_px = r->def.radius_px;
    a.priority = r->def.priority;
    return a;
}

/* The point `step` px ahead of r along its heading (negative: behind). */
static nspp_vec ahead_of(const nspp_robot *r, float step)
{
    float s, c;
    nspp_sincosf(r->heading_rad, &s, &c);
    nspp_vec p;
    p.x = r->pos.x + step * c;
    p.y = r->pos.y + step * s;
    return p;
}

/* While yielding the sector is replaced by a contact guard: the robot plans around the
 * near lower robots, and stops only if this tick's translation would bring it closer
 * than FLEET_GUARD_GAP_PX (below the planner's margin) to a lower robot. */
static int guard_cause(const nspp_fleet *f, int i, nspp_wheels w, float dt)
{
    const nspp_robot *a = &f->robots[i];
    const nspp_vec next = ahead_of(a, 0.5f * (w.vr + w.vl) * dt);
    for (int j = i + 1; j < f->n; j++) {
        const nspp_robot *b = &f->robots[j];
        const float sum = a->def.radius_px + b->def.radius_px;
        const float gap_now = dist_v(a->pos, b->pos) - sum;
        const float gap_next = dist_v(next, b->pos) - sum;
        if (gap_next < FLEET_GUARD_GAP_PX && gap_next < gap_now)
            return j;
    }
    return -1;
}

/* Back-off of a yielding robot without a detour: reverse along its heading at
 * FLEET_BACKOFF_SPEED of its speed while the body stays clear of obstacles, the boundary
 * (radius + margin) and every other robot and mover (sum of radii + margin), or at least
 * gets no closer to any of them. Writes the wheels and returns true when it may move. */
static bool backoff_wheels(const nspp_fleet *f, int i, float dt, nspp_wheels *out)
{
    const nspp_robot *a = &f->robots[i];
    const float v = -FLEET_BACKOFF_SPEED * a->def.speed_px_s;
    const float margin = f->def.planner.margin_px;
    const nspp_vec q = ahead_of(a, v * dt);
    if (!place_ok(f->def.map, q, a->def.radius_px + margin) && !place_ok(f->def.map, q, a->def.radius_px))
        return false;
    for (int j = 0; j < f->n + f->n_movers; j++) {
        if (j == i)
            continue;
        const nspp_vec c = j < f->n ? f->robots[j].pos : f->movers[j - f->n].pos;
        const float rr = j < f->n ? f->robots[j].def.radius_px : f->movers[j - f->n].def.radius_px;
        const float need = a->def.radius_px + rr + margin;
        const float now = dist_v(a->pos, c), next = dist_v(q, c);
        if (next < need && next < now)
            return false;
    }
    out->vl = out->vr = v;
    return true;
}

/* Nearest higher robot (gap between bodies): the usual reason for a missing route. */
static int nearest_higher(const nspp_fleet *f, int i)
{
    int best = -1;
    float best_gap = 0.0f;
    for (int j = 0; j < i; j++) {
        const float gap = dist_v(f->robots[i].pos, f->robots[j].pos) - f->robots[j].def.radius_px;
        if (best < 0 || gap < best_gap) {
            best = j;
            best_gap = gap;
        }
    }
    return best;
}

/* The next path point to steer at: the first one farther than the waypoint tolerance. */
static nspp_vec steer_target(const nspp_fleet *f, const nspp_robot *r)
{
    for (int k = 1; k < r->path.n; k++) {
        const nspp_vec q = nspp_vec_of(r->path.p[k]);
        if (dist_v(q, r->pos) > f->def.waypoint_tol_px)
            return q;
    }
    return r->leg_goal;
}

static void set_state(nspp_robot *r, nspp_robot_state s, float dt)
{
    if (s == NSPP_ROBOT_WAIT_SECTOR) {
        if (r->state != NSPP_ROBOT_WAIT_SECTOR)
            r->sector_waits++;
        r->sector_wait_s += dt;
    } else if (s == NSPP_ROBOT_WAIT_ROUTE) {
        if (r->state != NSPP_ROBOT_WAIT_ROUTE)
            r->route_waits++;
        r->route_wait_s += dt;
    }
    r->wait_time_s = (s == NSPP_ROBOT_WAIT_SECTOR || s == NSPP_ROBOT_WAIT_ROUTE) ? r->wait_time_s + dt : 0.0f;
    r->state = s;
}

static nspp_status step_robot(nspp_fleet *f, int i, float dt, nspp_wheels *out)
{
    nspp_robot *r = &f->robots[i];
    out->vl = out->vr = 0.0f;
    r->wait_on = -1;
    if (r->state == NSPP_ROBOT_ARRIVED) {
        r->wheels = *out;
        return NSPP_OK;
    }

    /* Leg bookkeeping: arrival, then the return leg of a round trip (§4.1). */
    if (dist_v(r->pos, r->leg_goal) <= f->def.arrive_tol_px) {
        r->legs_done++;
        r->path.n = 0;
        if (r->legs_done >= r->legs_total) {
            r->state = NSPP_ROBOT_ARRIVED;
            r->mode = NSPP_CONTROL_STOP;
            r->wheels = *out;
            r->yield_left_s = 0.0f;
            return NSPP_OK;
        }
        const nspp_vec from = r->leg_goal;
        r->leg_goal = r->leg_start;
        r->leg_start = from;
        r->best_rho = dist_v(r->pos, r->leg_goal);
        r->noprog_s = 0.0f;
    }

    /* Plan in this robot's own view (§3.1), hysteresis against its previous plan. */
    nspp_view view;
    view.n_disks = build_view(f, i, f->disks, NSPP_MAX_DISKS);
    view.disks = f->disks;
    view.prev = r->path.n > 0 ? &r->path : NULL;
    nspp_status st = NSPP_ERR_CAPACITY;
    if (view.n_disks <= NSPP_MAX_DISKS)
        st = nspp_planner_plan(&f->planners[r->planner], &view, round_pt(r->pos), round_pt(r->leg_goal),
                               &f->scratch_path);
    r->plan_status = st;
    if (st != NSPP_OK || f->scratch_path.n < 1) {
        /* No route this tick: wait in place (no spin, no drift) and replan next tick.
         * A yielding robot with no detour (a one-robot-wide aisle) backs off instead. */
        r->path.n = 0;
        r->mode = NSPP_CONTROL_STOP;
        r->wait_on = nearest_higher(f, i);
        nspp_robot_state s = NSPP_ROBOT_WAIT_ROUTE;
        if (r->yield_left_s > 0.0f && backoff_wheels(f, i, dt, out)) {
            s = NSPP_ROBOT_YIELDING;
            r->backoff_s += dt;
            /* Keep backing off while a robot it yields to has no route, is turning to
             * leave, is coming this way or is still near (its state and wheels are those of
             * the previous tick), up to backoff_max_s per yield: stopping as soon as it gets
             * a route lets this robot drive straight back in and block it again. */
            const float reach = FLEET_YIELD_REACH * f->def.avoid.sector_h * r->def.radius_px;
            for (int j = i + 1; j < f->n; j++) {
                const nspp_robot *b = &f->robots[j];
                if (!yield_sees(f, i, j) || b->state == NSPP_ROBOT_ARRIVED || r->backoff_s >= f->def.backoff_max_s)
                    continue;
                float bs, bc;
                nspp_sincosf(b->heading_rad, &bs, &bc);
                const float toward = (b->wheels.vr + b->wheels.vl) * ((r->pos.x - b->pos.x) * bc + (r->pos.y - b->pos.y) * bs);
                if (b->state == NSPP_ROBOT_WAIT_ROUTE || b->state == NSPP_ROBOT_ROTATING || toward > 0.0f ||
                    dist_v(r->pos, b->pos) < reach)
                    r->yield_left_s = nspp_maxf(r->yield_left_s, 2.0f * dt);
            }
        }
        set_state(r, s, dt);
        r->wheels = *out;
        return st == NSPP_ERR_CAPACITY ? st : NSPP_OK;
    }
    r->path = f->scratch_path;

    /* Wheel-speed law towards the next path point (§3.3). */
    nspp_control_def cd = f->def.control;
    cd.half_axle_px = r->half_axle_px;
    const nspp_vec target = steer_target(f, r);
    nspp_wheels w;
    r->mode = nspp_control_wheel_speeds(&cd, r->pos, r->heading_rad, target, r->def.speed_px_s, dt, &w);

    /* Sector avoidance (§3.4, Eq. 6) against every lower robot, arrived ones included. */
    int cause = -1;
    if (r->yield_left_s > 0.0f) {
        cause = guard_cause(f, i, w, dt);
    } else {
        const nspp_avoid_agent self = agent_of(r);
        for (int j = i + 1; j < f->n; j++) {
            const nspp_avoid_agent other = agent_of(&f->robots[j]);
            if (nspp_avoid_must_stop(&f->def.avoid, &self, &other, 1, NULL, NULL)) {
                if (cause < 0 || dist_v(r->pos, f->robots[j].pos) < dist_v(r->pos, f->robots[cause].pos))
                    cause = j;
            }
        }
    }
    /* A turn in place cannot hit anything: by default only translation waits. */
    const bool turning = r->mode == NSPP_CONTROL_ROTATE && !f->def.paper_strict;
    if (cause >= 0 && !turning) {
        r->wait_on = cause;
        r->mode = NSPP_CONTROL_STOP;
        set_state(r, NSPP_ROBOT_WAIT_SECTOR, dt);
        r->wheels = *out;
        return NSPP_OK;
    }
    *out = w;
    r->wheels = w;
    if (r->yield_left_s > 0.0f)
        set_state(r, NSPP_ROBOT_YIELDING, dt);
    else
        set_state(r, r->mode == NSPP_CONTROL_ROTATE ? NSPP_ROBOT_ROTATING : NSPP_ROBOT_DRIVING, dt);
    return NSPP_OK;
}

/* Waiting chains (README departure 8): a wait-for graph with one edge per waiting robot
 * (sector: to the lower robot in its sector; route: to the nearest higher robot).
 * Sector edges go to lower robots and route edges to higher ones, so every cycle holds a
 * sector wait. Rule (bounded, deterministic): the highest robot waiting on its sector in
 * a cycle that persisted cycle_s, or any sector-waiting robot that made no progress for
 * stall_s, yields for yield_s: it plans around the near lower robots and its sector
 * shrinks to a contact guard. */
static void resolve_chains(nspp_fleet *f, float dt)
{
    for (int i = 0; i < f->n; i++) {
        nspp_robot *r = &f->robots[i];
        if (r->state == NSPP_ROBOT_ARRIVED)
            continue;
        const float rho = dist_v(r->pos, r->leg_goal);
        if (rho < r->best_rho - f->def.progress_px) {
            r->best_rho = rho;
            r->noprog_s = 0.0f;
        } else {
            r->noprog_s += dt;
        }
        if (r->yield_left_s > 0.0f)
            r->yield_left_s = nspp_maxf(0.0f, r->yield_left_s - dt);
    }
    if (!f->def.resolve_chains)
        return;

    for (int i = 0; i < f->n; i++) {
        nspp_robot *r = &f->robots[i];
        /* Follow the wait-for edges from i at most n steps. */
        bool cycle = false;
        int v = r->wait_on;
        for (int steps = 0; v >= 0 && steps < f->n; steps++) {
            if (v == i) {
                cycle = true;
                break;
            }
            v = f->robots[v].wait_on;
        }
        r->cycle_time_s = cycle ? r->cycle_time_s + dt : 0.0f;
    }
    for (int i = 0; i < f->n; i++) {
        nspp_robot *r = &f->robots[i];
        if (r->state != NSPP_ROBOT_WAIT_SECTOR || r->yield_left_s > 0.0f)
            continue;
        bool go = r->noprog_s >= f->def.stall_s;
        if (!go && r->cycle_time_s >= f->def.cycle_s && r->cycle_time_s > 0.0f) {
            /* Highest sector waiter on its cycle: no smaller index on the cycle waits on its sector. */
            go = true;
            for (int v = r->wait_on; v >= 0 && v != i; v = f->robots[v].wait_on)
                if (v < i && f->robots[v].state == NSPP_ROBOT_WAIT_SECTOR) {
                    go = false;
                    break;
                }
        }
        if (go) {
            r->yield_left_s = f->def.yield_s;
            r->yield_mask = yield_set(f, i);
            r->backoff_s = 0.0f;
            r->yields++;
            r->noprog_s = 0.0f;
            r->cycle_time_s = 0.0f;
        }
    }
}

nspp_status nspp_fleet_step(nspp_fleet *f, float dt, nspp_wheels *out)
{
    NSPP_ASSERT(f != NULL);
    NSPP_ASSERT(out != NULL || f->n == 0);
    if (!(dt > 0.0f) || !finite_f(dt))
        return NSPP_ERR_INVALID;
    for (int k = 0; k < f->n_movers; k++)
        mover_advance(&f->movers[k], dt);
    nspp_status worst = NSPP_OK;
    for (int i = 0; i < f->n; i++) {
        const nspp_status st = step_robot(f, i, dt, &out[i]);
        if (st != NSPP_OK)
            worst = st;
    }
    resolve_chains(f, dt);
    f->time_s += dt;
    f->ticks++;
    return worst;
}

void nspp_fleet_integrate(nspp_fleet *f, const nspp_wheels *w, float dt)
{
    NSPP_ASSERT(f != NULL);
    NSPP_ASSERT(w != NULL || f->n == 0);
    for (int i = 0; i < f->n; i++) {
        nspp_robot *r = &f->robots[i];
        nspp_control_integrate(&r->pos, &r->heading_rad, w[i], r->half_axle_px, dt);
    }
}

nspp_status nspp_fleet_set_pose(nspp_fleet *f, int i, nspp_vec pos, float heading_rad)
{
    NSPP_ASSERT(f != NULL);
    if (i < 0 || i >= f->n || !finite_f(pos.x) || !finite_f(pos.y) || !finite_f(heading_rad))
        return NSPP_ERR_INVALID;
    f->robots[i].pos = pos;
    f->robots[i].heading_rad = nspp_control_wrap_angle(heading_rad);
    return NSPP_OK;
}

int nspp_fleet_count(const nspp_fleet *f)
{
    NSPP_ASSERT(f != NULL);
    return f->n;
}

const nspp_robot *nspp_fleet_robot(const nspp_fleet *f, int i)
{
    NSPP_ASSERT(f != NULL);
    return i >= 0 && i < f->n ? &f->robots[i] : NULL;
}

int nspp_fleet_mover_count(const nspp_fleet *f)
{
    NSPP_ASSERT(f != NULL);
    return f->n_movers;
}

nspp_disk nspp_fleet_mover(const nspp_fleet *f, int k)
{
    NSPP_ASSERT(f != NULL);
    if (k < 0 || k >= f->n_movers) {
        nspp_disk d = {{0.0f, 0.0f}, 0.0f};
        return d;
    }
    return disk_of(f->movers[k].pos, f->movers[k].def.radius_px);
}

int nspp_fleet_view(const nspp_fleet *f, int i, nspp_disk *disks, int max)
{
    NSPP_ASSERT(f != NULL);
    NSPP_ASSERT(disks != NULL || max <= 0);
    if (i < 0 || i >= f->n)
        return 0;
    return build_view(f, i, disks, max);
}

bool nspp_fleet_done(const nspp_fleet *f)
{
    NSPP_ASSERT(f != NULL);
    for (int i = 0; i < f->n; i++)
        if (f->robots[i].state != NSPP_ROBOT_ARRIVED)
            return false;
    return true;
}
