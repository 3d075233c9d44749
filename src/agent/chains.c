/* Part of src/agent.c (one translation unit: it includes this file at this point, so the
 * static helpers above are in scope). Waiting chains (docs/paper.md#waiting-chains): who
 * waits on whom, cycles and stalls resolved by one robot yielding, the route yield under a
 * large pose error. */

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
