/* Part of src/agent.c (one translation unit: it includes this file at this point, so the
 * static helpers above are in scope). The fault model (docs/faults.md): peers predicted to
 * the present and grown by their message age and the stated pose error, lost peers, the
 * safety guard, the own pose moved on by its latency and smoothed, the mover lanes and the
 * escape out of them. */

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
