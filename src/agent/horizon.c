/* Part of src/agent.c (one translation unit: it includes this file at this point, so the
 * static helpers above are in scope). The horizon rules: planning around where higher
 * robots will be (the look-ahead, docs/paper.md#peer-lookahead), the view bounded by
 * relevance (docs/paper.md#bounded-view), following a higher robot (docs/paper.md#follow-
 * higher) and the view a plan sees. */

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
