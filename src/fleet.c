/* N agents on an ideal bus (see include/nspp/fleet.h). */
#include <math.h>
#include <string.h>

#include <nspp/fleet.h>
#include <nspp/geom.h>

#include "nspp_math.h"

static bool finite_f(float x)
{
    return x == x && fabsf(x) < 1e30f;
}

nspp_fleet_def nspp_fleet_def_default(void)
{
    /* The paper's tunables have one source: the agent's defaults (the fleet hands them to
     * every agent it makes). */
    const nspp_agent_def a = nspp_agent_def_default();
    nspp_fleet_def d;
    d.map = NULL;
    d.robots = NULL;
    d.n_robots = 0;
    d.movers = NULL;
    d.n_movers = 0;
    d.planner = a.planner;
    d.control = a.control;
    d.avoid = a.avoid;
    d.arrive_tol_px = a.arrive_tol_px;
    d.waypoint_tol_px = a.waypoint_tol_px;
    d.resolve_chains = a.resolve_chains;
    d.stall_s = a.stall_s;
    d.cycle_s = a.cycle_s;
    d.yield_s = a.yield_s;
    d.progress_px = a.progress_px;
    d.mover_lookahead_s = a.mover_lookahead_s;
    d.peer_lookahead_s = a.peer_lookahead_s;
    d.follow_deg = a.follow_deg;
    d.steer_near_movers = a.steer_near_movers;
    d.bounded_view = a.bounded_view;
    d.park_aside = a.park_aside;
    d.backoff_max_s = a.backoff_max_s;
    d.paper_strict = a.paper_strict;
    return d;
}

static float dist_v(nspp_vec a, nspp_vec b)
{
    const float dx = a.x - b.x, dy = a.y - b.y;
    return sqrtf(dx * dx + dy * dy);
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
void nspp_mover_advance(nspp_mover *m, float dt)
{
    NSPP_ASSERT(m != NULL);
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


/* The mover's velocity now: its speed along the current segment, in its direction. */
static nspp_vec mover_velocity(const nspp_mover *m)
{
    nspp_vec v = {0.0f, 0.0f};
    if (m->length_px <= 0.0f || m->def.speed_px_s <= 0.0f)
        return v;
    float s = m->s_px;
    const nspp_mover_def *d = &m->def;
    for (int k = 1; k < d->n; k++) {
        const nspp_vec a = nspp_vec_of(d->path[k - 1]), b = nspp_vec_of(d->path[k]);
        const float seg = dist_v(a, b);
        /* At a joint, the segment it is about to walk. */
        const bool here = m->dir > 0.0f ? (s < seg || k == d->n - 1) : (s <= seg || k == d->n - 1);
        if (here && seg > 0.0f) {
            const float g = m->dir * d->speed_px_s / seg;
            v.x = g * (b.x - a.x);
            v.y = g * (b.y - a.y);
            return v;
        }
        s -= seg;
    }
    return v;
}

static nspp_status mover_def_validate(const nspp_mover_def *m)
{
    if (m->n > NSPP_MAX_MOVER_POINTS)
        return NSPP_ERR_CAPACITY;
    if (m->n < 1 || m->path == NULL || !(m->radius_px > 0.0f) || !finite_f(m->radius_px) ||
        !(m->speed_px_s >= 0.0f) || !finite_f(m->speed_px_s))
        return NSPP_ERR_INVALID;
    return NSPP_OK;
}

nspp_status nspp_mover_init(nspp_mover *m, const nspp_mover_def *def)
{
    NSPP_ASSERT(m != NULL);
    NSPP_ASSERT(def != NULL);
    const nspp_status st = mover_def_validate(def);
    if (st != NSPP_OK)
        return st;
    m->def = *def;
    m->length_px = mover_length(&m->def);
    m->s_px = 0.0f;
    m->dir = 1.0f;
    m->pos = nspp_vec_of(m->def.path[0]);
    return NSPP_OK;
}

nspp_agent_mover nspp_mover_observe(const nspp_mover *m)
{
    NSPP_ASSERT(m != NULL);
    nspp_agent_mover o;
    o.pos = m->pos;
    o.vel = mover_velocity(m);
    o.radius_px = m->def.radius_px;
    return o;
}

/* ------------------------------------------------------------------ init */

static nspp_agent_def agent_def_of(const nspp_fleet_def *def, const nspp_robot_def *r)
{
    nspp_agent_def a = nspp_agent_def_default();
    a.robot = *r;
    a.planner = def->planner;
    a.control = def->control;
    a.avoid = def->avoid;
    a.arrive_tol_px = def->arrive_tol_px;
    a.waypoint_tol_px = def->waypoint_tol_px;
    a.resolve_chains = def->resolve_chains;
    a.stall_s = def->stall_s;
    a.cycle_s = def->cycle_s;
    a.yield_s = def->yield_s;
    a.backoff_max_s = def->backoff_max_s;
    a.progress_px = def->progress_px;
    a.mover_lookahead_s = def->mover_lookahead_s;
    a.peer_lookahead_s = def->peer_lookahead_s;
    a.follow_deg = def->follow_deg;
    a.steer_near_movers = def->steer_near_movers;
    a.bounded_view = def->bounded_view;
    a.park_aside = def->park_aside;
    a.paper_strict = def->paper_strict;
    return a;
}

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
        const nspp_status ms = mover_def_validate(&def->movers[k]);
        if (ms != NSPP_OK)
            return ms;
    }
    for (int i = 0; i < def->n_robots; i++) {
        const nspp_robot_def *r = &def->robots[i];
        for (int j = 0; j < i; j++)
            if (def->robots[j].priority == r->priority)
                return NSPP_ERR_INVALID;
        const nspp_agent_def ad = agent_def_of(def, r);
        const nspp_status st = nspp_agent_def_validate(&ad, def->map);
        if (st != NSPP_OK)
            return st;
    }
    return NSPP_OK;
}

/* Robot i's mirror from its agent: the agent's state, the pose the fleet keeps. */
static int index_of(const nspp_fleet *f, int priority)
{
    int lo = 0, hi = f->n;
    while (lo < hi) {
        const int mid = (lo + hi) / 2;
        if (f->robots[mid].def.priority < priority)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < f->n && f->robots[lo].def.priority == priority ? lo : -1;
}

static void mirror(nspp_fleet *f, int i)
{
    nspp_robot *r = &f->robots[i];
    const nspp_agent *a = &f->agents[i];
    r->state = a->state;
    r->path = a->path;
    r->legs_done = a->legs_done;
    r->legs_total = a->legs_total;
    r->sector_waits = a->sector_waits;
    r->route_waits = a->route_waits;
    r->yields = a->yields;
    r->sector_wait_s = a->sector_wait_s;
    r->route_wait_s = a->route_wait_s;
    r->leg_start = a->leg_start;
    r->leg_goal = a->leg_goal;
    r->wheels = a->wheels;
    r->mode = a->mode;
    r->wait_on = a->waits_for > 0 ? index_of(f, a->waits_for) : -1;
    r->plan_status = a->plan_status;
    r->half_axle_px = a->half_axle_px;
    r->wait_time_s = a->wait_time_s;
    r->noprog_s = a->noprog_s;
    r->best_rho = a->best_rho;
    r->cycle_time_s = a->cycle_time_s;
    r->yield_left_s = a->yield_left_s;
    r->backoff_s = a->backoff_s;
    nspp_robot_set_clear(&r->yield_set);
    for (int s = 0; s < a->peers.n; s++)
        if (nspp_robot_set_has(&a->yield_to, s))
            nspp_robot_set_add(&r->yield_set, index_of(f, a->peers.peers[s].msg.priority));
}

/* The ideal bus: every robot's message, encoded and decoded, delivered to every other
 * robot at once. Returns the worst status (a message that does not encode, a full
 * table): NSPP_OK with valid defs. */
static nspp_status bus_exchange(nspp_fleet *f)
{
    nspp_status worst = NSPP_OK;
    for (int j = 0; j < f->n; j++) {
        nspp_peer_msg m, got;
        uint8_t wire[NSPP_MSG_BYTES];
        nspp_agent_message(&f->agents[j], &m);
        nspp_status st = nspp_msg_encode(&m, wire, sizeof wire);
        if (st == NSPP_OK)
            st = nspp_msg_decode(wire, sizeof wire, &got);
        if (st != NSPP_OK) {
            worst = st;
            continue;
        }
        for (int i = 0; i < f->n; i++) {
            if (i == j)
                continue;
            const nspp_status rs = nspp_agent_receive(&f->agents[i], &got, f->time_s);
            if (rs != NSPP_OK)
                worst = rs;
            f->bus_messages++;
        }
    }
    return worst;
}

#if NSPP_ROADMAP_MAX_NODES > 0
/* docs/scale.md#shared-roadmap. The static roadmap depends on the floor and the robot's
 * radius, margin and cell only, so the agents of one fleet share it: the first agent of a
 * radius builds it (or takes the caller's compiled one), every later agent of the same
 * planner def gets a const view of that one (nspp_planner_def.roadmap), and builds
 * nothing. Returns the agent whose roadmap agent i is to use, or -1 (the caller's, or
 * build its own). */
static int shared_source(const nspp_fleet *f, int i, const nspp_agent_def *ad)
{
    if (!(ad->planner.window_px > 0.0f))
        return -1;
    for (int j = 0; j < i; j++) {
        const nspp_planner *p = &f->agents[j].planner;
        if (p->rm.n_nodes > 0 && p->def.radius_px == ad->robot.radius_px && p->rm.radius_px == ad->robot.radius_px)
            return j;
    }
    return -1;
}
#endif

NSPP_CONFIG_DEFINE_SYMBOL

nspp_status (nspp_fleet_init)(nspp_fleet *f, const nspp_fleet_def *def, size_t sizeof_fleet)
{
    NSPP_ASSERT(f != NULL);
    NSPP_ASSERT(def != NULL);
    NSPP_CONFIG_CHECK(nspp_fleet, sizeof_fleet);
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
    f->bus_messages = 0;
    f->n = def->n_robots;
    f->n_movers = def->n_movers;

    /* Robots sorted by priority (insertion sort: n is small and it is stable). */
    for (int i = 0; i < f->n; i++) {
        const nspp_robot_def *r = &def->robots[i];
        int at = i;
        while (at > 0 && f->robots[at - 1].def.priority > r->priority) {
            f->robots[at] = f->robots[at - 1];
            at--;
        }
        nspp_robot *rb = &f->robots[at];
        memset(rb, 0, sizeof *rb);
        rb->def = *r;
        rb->pos = r->start;
        rb->heading_rad = nspp_control_wrap_angle(r->heading_rad);
    }
    for (int i = 0; i < f->n; i++) {
        nspp_agent_def ad = agent_def_of(def, &f->robots[i].def);
#if NSPP_ROADMAP_MAX_NODES > 0
        const int src = shared_source(f, i, &ad);
        if (src >= 0 && ad.planner.roadmap == NULL)
            ad.planner.roadmap = &f->agents[src].planner.rm;
#if NSPP_PLANNER_FLOOR
        /* docs/scale.md#shared-static-layer: the grid's static layer and the static sites
         * too, so a later agent rasterises nothing and places no site. */
        f->floor[i] = (nspp_floor){0};
        if (src >= 0 && ad.planner.floor == NULL && f->floor[src].words != NULL)
            ad.planner.floor = &f->floor[src];
#endif
#endif
        const nspp_status st = nspp_agent_init(&f->agents[i], &ad, def->map);
        if (st != NSPP_OK)
            return st;
#if NSPP_PLANNER_FLOOR
        if (src < 0 && ad.planner.window_px > 0.0f && ad.planner.floor == NULL)
            (void)nspp_planner_floor_view(&f->agents[i].planner, &f->floor[i]); /* none: stays zero */
#endif
        mirror(f, i);
    }
    for (int k = 0; k < f->n_movers; k++)
        (void)nspp_mover_init(&f->movers[k], &def->movers[k]); /* validated above */
    return bus_exchange(f);
}

/* ------------------------------------------------------------------ views (display) */

static nspp_disk disk_of(nspp_vec c, float r)
{
    nspp_disk d;
    d.c = c;
    d.r = r;
    return d;
}

/* What agent i plans around (agent.c build_view), from the true poses. */
static int build_view(const nspp_fleet *f, int i, nspp_disk *disks, int max)
{
    int n = 0;
    const float h = 0.5f * f->def.mover_lookahead_s;
    for (int k = 0; k < f->n_movers; k++, n++) {
        if (n >= max)
            continue;
        const nspp_vec v = mover_velocity(&f->movers[k]);
        nspp_vec c = f->movers[k].pos;
        c.x += h * v.x;
        c.y += h * v.y;
        disks[n] = disk_of(c, f->movers[k].def.radius_px + h * sqrtf(v.x * v.x + v.y * v.y));
    }
    const nspp_robot *a = &f->robots[i];
    for (int j = 0; j < f->n; j++) {
        if (j == i || (j > i && !(a->yield_left_s > 0.0f && nspp_robot_set_has(&a->yield_set, j))))
            continue;
        if (n < max)
            disks[n] = disk_of(f->robots[j].pos, f->robots[j].def.radius_px);
        n++;
    }
    return n;
}

/* ------------------------------------------------------------------ step */

nspp_status nspp_fleet_step(nspp_fleet *f, float dt, nspp_wheels *out)
{
    NSPP_ASSERT(f != NULL);
    NSPP_ASSERT(out != NULL || f->n == 0);
    if (!(dt > 0.0f) || !finite_f(dt))
        return NSPP_ERR_INVALID;
    for (int k = 0; k < f->n_movers; k++) {
        nspp_mover_advance(&f->movers[k], dt);
        f->observed[k] = nspp_mover_observe(&f->movers[k]);
    }
    /* Everyone hears everyone's present pose, then every agent steps on what it heard. */
    nspp_status worst = bus_exchange(f);
    for (int i = 0; i < f->n; i++) {
        nspp_agent_input in;
        in.time_s = f->time_s;
        in.dt_s = dt;
        in.pos = f->robots[i].pos;
        in.heading_rad = f->robots[i].heading_rad;
        in.movers = f->observed;
        in.n_movers = f->n_movers;
        const nspp_status st = nspp_agent_step(&f->agents[i], &in, &out[i]);
        if (st != NSPP_OK)
            worst = st;
    }
    /* The new states go out at once, and each agent applies the chain rule with them. */
    const nspp_status bs = bus_exchange(f);
    if (bs != NSPP_OK)
        worst = bs;
    for (int i = 0; i < f->n; i++) {
        nspp_agent_resolve_chains(&f->agents[i]);
        mirror(f, i);
    }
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
        (void)nspp_agent_set_pose(&f->agents[i], r->pos, r->heading_rad, f->time_s);
    }
}

nspp_status nspp_fleet_set_pose(nspp_fleet *f, int i, nspp_vec pos, float heading_rad)
{
    NSPP_ASSERT(f != NULL);
    if (i < 0 || i >= f->n || !finite_f(pos.x) || !finite_f(pos.y) || !finite_f(heading_rad))
        return NSPP_ERR_INVALID;
    f->robots[i].pos = pos;
    f->robots[i].heading_rad = nspp_control_wrap_angle(heading_rad);
    return nspp_agent_set_pose(&f->agents[i], f->robots[i].pos, f->robots[i].heading_rad, f->time_s);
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

const nspp_agent *nspp_fleet_agent(const nspp_fleet *f, int i)
{
    NSPP_ASSERT(f != NULL);
    return i >= 0 && i < f->n ? &f->agents[i] : NULL;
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
        if (!nspp_agent_done(&f->agents[i])) /* parked at its goal, not aside */
            return false;
    return true;
}
