/* Part of src/agent.c (one translation unit: it includes this file at this point, so the
 * static helpers above are in scope). One tick's motion: no route (wait or back off), the
 * sector rule with speed scaling and moving priority, the full-diagram retry and the stuck
 * rule of windowed floors, and drive(), which plans, runs the wheel law and applies the
 * guard. */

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
