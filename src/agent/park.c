/* Part of src/agent.c (one translation unit: it includes this file at this point, so the
 * static helpers above are in scope). Parked robots give way
 * (docs/paper.md#parked-give-way): a robot parked at its goal that a waiting robot names
 * steps aside to a spot and comes back. */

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
