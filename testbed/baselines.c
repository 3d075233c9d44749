/* Baseline multi-robot navigation methods (see baselines.h).
 *
 * SDA and ROA are *reconstructions*: the full text of Ali, Rashid, Frasca and Fortuna,
 * Robot. Auton. Syst. 75 (2016) 119-128 (ref. [33] of the NSPP paper) is not available
 * here, so both follow the one-sentence descriptions in the issue and are labelled so
 * in every output. ORCA follows the geometry of van den Berg, Guy, Lin and Manocha,
 * "Reciprocal n-body collision avoidance" (ISRR 2009 / STAR 70, 2011); on a map its
 * obstacle lines and every method's global route are in baselines_route.c, WHCA in
 * baselines_whca.c (docs/baselines.md).
 *
 * All of them drive the same robot as NSPP: differential drive, wheel speeds, half axle
 * l = radius, wheel speed bounded by the robot's speed, forward speed = speed. */
#include "baselines_int.h"

#include <math.h>
#include <string.h>

/* ---------------------------------------------------------------- tunables */
/* Conflict prediction horizon of SDA/ROA, s, and the clearance they keep, px. */
#define TB_PRED_HORIZON_S 2.0f
#define TB_SAFE_MARGIN_PX 6.0f
/* ROA: heading of the conflict-free test while "holding", and the turn step, rad. */
#define TB_ROA_TURN_FRACTION 0.5f
/* ORCA: time horizon against moving robots and against parked ones, s; the extra
 * radius that absorbs the unicycle's tracking error, px. */
#define TB_ORCA_TAU_S 2.0f
#define TB_ORCA_TAU_STATIC_S 0.8f
#define TB_ORCA_MARGIN_PX 2.0f
/* ORCA: time horizon against static obstacles, s (a robot may come this close in time
 * to a wall: it slows down approaching one, and slides along it freely). */
#define TB_ORCA_TAU_OBST_S 1.0f
/* Route points count as passed this close, px. */
#define TB_ROUTE_REACH_PX 4.0f
/* ORCA keeps its disk this far from static obstacles: its margin plus the slack of the
 * route grid (half a cell diagonal), so the controlled point stays where routes start. */
#define TB_ORCA_OBST_MARGIN_PX (TB_ORCA_MARGIN_PX + 3.0f)
/* ORCA deadlock breaker: a robot slower than this fraction of its speed (far from its
 * goal) turns its preferred velocity to the right by this many rad per second of being
 * slow, up to the maximum. */
#define TB_ORCA_STUCK_FRACTION 0.2f
#define TB_ORCA_STUCK_RATE 1.0f
#define TB_ORCA_STUCK_MAX_RAD 1.2f
/* ... forgetting this many times faster once it moves, and not within this many radii
 * of its goal. */
#define TB_ORCA_STUCK_DECAY 4.0f
#define TB_ORCA_STUCK_NEAR 4.0f
/* Symmetry breaker: every robot's preferred direction is turned clockwise (to its
 * right) by this base angle plus a per-robot step (index mod 4), rad. Deterministic. */
#define TB_BIAS_BASE_RAD 0.03f
#define TB_BIAS_STEP_RAD 0.005f
/* Inside this distance of the goal a robot stops, px. */
#define TB_GOAL_EPS_PX 0.5f
#define TB_EPS 1e-6f

static const char *const k_names[TB_METHOD_COUNT] = {"nspp", "sda", "roa", "orca", "whca"};
static const char *const k_labels[TB_METHOD_COUNT] = {
    "NSPP (Huang, Wang & Sun 2021)",
    "SDA (reconstruction of Ali et al. 2016: shortest-distance tangent)",
    "ROA (reconstruction of Ali et al. 2016: reciprocal orientation)",
    "ORCA (van den Berg et al. 2011, on an offset point of the unicycle)",
    "WHCA (windowed space-time prioritized planning with reservations, Silver 2005)",
};

int tb_method_parse(const char *name, tb_method *m)
{
    if (!name || !m)
        return -1;
    for (int i = 0; i < TB_METHOD_COUNT; i++) {
        if (strcmp(name, k_names[i]) == 0) {
            *m = (tb_method)i;
            return 0;
        }
    }
    return -1;
}

const char *tb_method_name(tb_method m)
{
    return (m >= 0 && m < TB_METHOD_COUNT) ? k_names[m] : "?";
}

const char *tb_method_label(tb_method m)
{
    return (m >= 0 && m < TB_METHOD_COUNT) ? k_labels[m] : "?";
}

void tb_baseline_reset(tb_baseline_state *st, int n)
{
    memset(st, 0, sizeof *st);
    st->n = n;
}

/* ---------------------------------------------------------------- small vector maths */
static nspp_vec v2(float x, float y)
{
    nspp_vec r = {x, y};
    return r;
}
static nspp_vec vadd(nspp_vec a, nspp_vec b) { return v2(a.x + b.x, a.y + b.y); }
static nspp_vec vsub(nspp_vec a, nspp_vec b) { return v2(a.x - b.x, a.y - b.y); }
static nspp_vec vscale(nspp_vec a, float s) { return v2(a.x * s, a.y * s); }
static float vdot(nspp_vec a, nspp_vec b) { return a.x * b.x + a.y * b.y; }
static float vdet(nspp_vec a, nspp_vec b) { return a.x * b.y - a.y * b.x; }
static float vlen(nspp_vec a) { return sqrtf(vdot(a, a)); }
static nspp_vec vrot(nspp_vec a, float ang)
{
    float c = cosf(ang), s = sinf(ang);
    return v2(c * a.x - s * a.y, s * a.x + c * a.y);
}
static float clampf(float x, float lo, float hi) { return x < lo ? lo : (x > hi ? hi : x); }
static float wrap_pi(float a)
{
    while (a > NSPP_PI)
        a -= 2.0f * NSPP_PI;
    while (a < -NSPP_PI)
        a += 2.0f * NSPP_PI;
    return a;
}

nspp_wheels tb_wheels_of(float v_px_s, float w_rad_s, float half_axle_px)
{
    nspp_wheels out = {v_px_s - half_axle_px * w_rad_s, v_px_s + half_axle_px * w_rad_s};
    return out;
}

/* Turn rate that brings the heading onto `target_rad` within one tick without
 * overshoot (docs/paper.md#no-overshoot), bounded by the wheel speed. */
static float turn_rate(const tb_agent *a, float target_rad, float dt)
{
    float wmax = a->speed_px_s / a->radius_px;
    float e = wrap_pi(target_rad - a->heading_rad);
    return clampf(e / dt, -wmax, wmax);
}

/* Drive towards a desired velocity: turn towards it, forward speed = its projection on
 * the heading (never backwards), wheel speeds within +-speed. */
static nspp_wheels drive_velocity(const tb_agent *a, nspp_vec vd, float dt)
{
    float s = vlen(vd);
    if (s < TB_EPS)
        return tb_wheels_of(0.0f, 0.0f, a->radius_px);
    float target = atan2f(vd.y, vd.x);
    float w = turn_rate(a, target, dt);
    float e = wrap_pi(target - a->heading_rad);
    float v = s * cosf(e);
    if (v < 0.0f)
        v = 0.0f;
    float vmax = a->speed_px_s - a->radius_px * fabsf(w);
    if (v > vmax)
        v = vmax;
    return tb_wheels_of(v, w, a->radius_px);
}

nspp_wheels tb_drive_velocity(const tb_agent *a, nspp_vec vd, float dt)
{
    return drive_velocity(a, vd, dt);
}

/* Preferred velocity: straight at the goal at full speed, slowing so the last tick
 * lands on it. */
static nspp_vec pref_velocity(const tb_agent *a, float dt)
{
    nspp_vec d = vsub(a->goal, a->pos);
    float dist = vlen(d);
    if (dist < TB_GOAL_EPS_PX)
        return v2(0.0f, 0.0f);
    float s = a->speed_px_s;
    if (s * dt > dist)
        s = dist / dt;
    return vscale(d, s / dist);
}

/* Symmetry breaker for the reciprocal methods (see TB_BIAS_*). */
static float bias_rad(int i)
{
    return -(TB_BIAS_BASE_RAD + TB_BIAS_STEP_RAD * (float)(i % 4));
}

/* ---------------------------------------------------------------- conflict prediction */
/* Closest approach of robot i moving with velocity vi and robot j moving with its
 * measured velocity (zero when parked) within the horizon. Returns the predicted
 * minimum centre distance; *t_out its time. */
static float closest_approach(const tb_agent *ai, nspp_vec vi, const tb_agent *aj, float horizon,
                              float *t_out)
{
    nspp_vec d = vsub(aj->pos, ai->pos);
    nspp_vec vj = aj->arrived ? v2(0.0f, 0.0f) : aj->vel;
    nspp_vec w = vsub(vj, vi);
    float ww = vdot(w, w);
    float t = 0.0f;
    if (ww > TB_EPS)
        t = clampf(-vdot(d, w) / ww, 0.0f, horizon);
    if (t_out)
        *t_out = t;
    return vlen(vadd(d, vscale(w, t)));
}

/* Index of the most imminent robot in conflict with robot i if it moved with vi, or -1. */
static int first_conflict(const tb_agent *ag, int n, int i, nspp_vec vi)
{
    int best = -1;
    float best_t = 1e30f;
    for (int j = 0; j < n; j++) {
        if (j == i)
            continue;
        float t;
        float safe = ag[i].radius_px + ag[j].radius_px + TB_SAFE_MARGIN_PX;
        float dmin = closest_approach(&ag[i], vi, &ag[j], TB_PRED_HORIZON_S, &t);
        if (dmin < safe && t < best_t) {
            best_t = t;
            best = j;
        }
    }
    return best;
}

static nspp_vec heading_velocity(const tb_agent *a, float heading)
{
    return v2(a->speed_px_s * cosf(heading), a->speed_px_s * sinf(heading));
}

/* ---------------------------------------------------------------- SDA (reconstruction) */
/* On a predicted conflict within the horizon TB_SDA_HORIZON_S, the robot steers to the
 * tangent of the other robot's safety circle that gives the shorter way to the target
 * (tangent leg + straight line on from the tangent point). The safety circle has radius
 * r_i + r_j + TB_SDA_MARGIN_PX; the margin absorbs the unicycle's turning lag (up to
 * about 0.3 s to turn a right angle). Tangents are taken on a circle TB_SDA_PAD_PX
 * larger, so a tangent clears the circle instead of grazing it.
 *
 * Several conflicts at once are the rule on the circle benchmark, so a tangent is only
 * taken when it is itself conflict-free against every other robot. In this order:
 *   1. the tangents of the circles in conflict with the straight line, full speed;
 *   2. the tangents of every other robot's circle, full speed;
 *   3. any of those, or the straight line, at TB_SDA_SLOW_FRACTION of the speed;
 *   4. none is free: stop and turn on the spot towards the better tangent of the most
 *      imminent conflict (a "least bad" tangent would drive into the others).
 * Within a level the shortest way wins; ways within TB_SDA_TIE_PX of each other go to
 * the right-hand (clockwise) one, so in symmetric starts everybody passes on the right.
 * Finally the motion the wheels really produce (forward along the current heading,
 * which lags the chosen direction) is checked too: when it is in conflict the robot
 * only turns. Other robots are predicted with their measured velocities, parked ones
 * as static disks; inside a safety circle any closing motion counts as a conflict. */
#define TB_SDA_HORIZON_S 3.0f
#define TB_SDA_MARGIN_PX 10.0f
#define TB_SDA_PAD_PX 2.0f
#define TB_SDA_SLOW_FRACTION 0.5f
#define TB_SDA_TIE_PX 0.5f

static float sda_safe_radius(const tb_agent *a, const tb_agent *b)
{
    return a->radius_px + b->radius_px + TB_SDA_MARGIN_PX;
}

/* Is robot i moving with velocity vi in conflict with robot j within the horizon? */
static bool sda_conflict(const tb_agent *ag, int i, nspp_vec vi, int j)
{
    const tb_agent *a = &ag[i], *b = &ag[j];
    float R = sda_safe_radius(a, b);
    nspp_vec d = vsub(b->pos, a->pos);
    nspp_vec w = vsub(b->arrived ? v2(0.0f, 0.0f) : b->vel, vi);
    float dw = vdot(d, w);
    if (vdot(d, d) < R * R)
        return dw < -TB_EPS; /* inside: closing at all is a conflict */
    float ww = vdot(w, w);
    float t = ww > TB_EPS ? clampf(-dw / ww, 0.0f, TB_SDA_HORIZON_S) : 0.0f;
    nspp_vec c = vadd(d, vscale(w, t));
    return vdot(c, c) < R * R;
}

/* Robot i's velocity vi is conflict-free against every other robot. */
static bool sda_free(const tb_agent *ag, int n, int i, nspp_vec vi)
{
    for (int j = 0; j < n; j++)
        if (j != i && sda_conflict(ag, i, vi, j))
            return false;
    return true;
}

/* Shorter way, or a tie won by the right-hand (clockwise of the current best) one. */
static bool sda_better(float len, nspp_vec dir, float best_len, nspp_vec best_dir)
{
    if (len < best_len - TB_SDA_TIE_PX)
        return true;
    return len <= best_len + TB_SDA_TIE_PX && vdet(best_dir, dir) < 0.0f;
}

/* Where a robot with nothing free faces while it waits: the better tangent of the most
 * imminent conflict k, or, inside k's circle, away from k turned to the right. */
static nspp_vec sda_wait_facing(const tb_agent *a, const tb_agent *b, nspp_vec ug)
{
    nspp_vec d = vsub(b->pos, a->pos);
    float dist = vlen(d);
    if (dist < TB_EPS)
        return ug;
    nspp_vec u = vscale(d, 1.0f / dist);
    float Rt = sda_safe_radius(a, b) + TB_SDA_PAD_PX;
    if (dist <= Rt)
        return vrot(vscale(u, -1.0f), 0.5f * NSPP_PI); /* away, sliding right */
    float half = asinf(Rt / dist);
    float tlen = sqrtf(dist * dist - Rt * Rt);
    nspp_vec r = vrot(u, -half), l = vrot(u, half);
    float lr = tlen + vlen(vsub(a->goal, vadd(a->pos, vscale(r, tlen))));
    float ll = tlen + vlen(vsub(a->goal, vadd(a->pos, vscale(l, tlen))));
    return ll < lr - TB_SDA_TIE_PX ? l : r;
}

static nspp_wheels sda_step(const tb_agent *ag, int n, int i, float dt)
{
    const tb_agent *a = &ag[i];
    nspp_vec pref = pref_velocity(a, dt);
    float ps = vlen(pref);
    if (ps < TB_EPS)
        return tb_wheels_of(0.0f, 0.0f, a->radius_px);
    nspp_vec ug = vscale(pref, 1.0f / ps);
    nspp_vec vd = pref; /* desired velocity */
    if (!sda_free(ag, n, i, pref)) {
        /* Candidates: the two tangents of every other robot's circle (none while inside
         * it), the way to the target through them, and whether that robot is in
         * conflict with the straight line. */
        nspp_vec dirs[2 * NSPP_MAX_ROBOTS];
        float lens[2 * NSPP_MAX_ROBOTS];
        bool conf[2 * NSPP_MAX_ROBOTS];
        int m = 0, first_k = -1;
        float first_t = 1e30f;
        for (int k = 0; k < n; k++) {
            if (k == i)
                continue;
            const tb_agent *b = &ag[k];
            bool ck = sda_conflict(ag, i, pref, k);
            if (ck) {
                float t;
                (void)closest_approach(a, pref, b, TB_SDA_HORIZON_S, &t);
                if (t < first_t) {
                    first_t = t;
                    first_k = k;
                }
            }
            nspp_vec d = vsub(b->pos, a->pos);
            float dist = vlen(d);
            float Rt = sda_safe_radius(a, b) + TB_SDA_PAD_PX;
            if (dist <= Rt)
                continue;
            float half = asinf(Rt / dist);
            float tlen = sqrtf(dist * dist - Rt * Rt);
            nspp_vec u = vscale(d, 1.0f / dist);
            for (int side = 0; side < 2; side++) { /* 0: right-hand tangent */
                nspp_vec dir = vrot(u, side == 0 ? -half : half);
                dirs[m] = dir;
                lens[m] = tlen + vlen(vsub(a->goal, vadd(a->pos, vscale(dir, tlen))));
                conf[m] = ck;
                m++;
            }
        }
        /* The straight line, slow, is a level-2 candidate too (its way: the distance). */
        dirs[m] = ug;
        lens[m] = vlen(vsub(a->goal, a->pos));
        conf[m] = true;
        int best = -1;
        float best_sp = 0.0f;
        for (int level = 0; level < 3 && best < 0; level++) {
            float sp = level < 2 ? a->speed_px_s : TB_SDA_SLOW_FRACTION * a->speed_px_s;
            for (int c = 0; c < (level < 2 ? m : m + 1); c++) {
                if ((level == 0 && !conf[c]) || (level == 1 && conf[c]))
                    continue;
                if (best >= 0 && !sda_better(lens[c], dirs[c], lens[best], dirs[best]))
                    continue;
                float spc = c == m ? TB_SDA_SLOW_FRACTION * ps : sp;
                if (sda_free(ag, n, i, vscale(dirs[c], spc))) {
                    best = c;
                    best_sp = spc;
                }
            }
        }
        if (best < 0) {
            /* Nothing is free: stop and turn on the spot. */
            nspp_vec face = first_k >= 0 ? sda_wait_facing(a, &ag[first_k], ug) : ug;
            float w = turn_rate(a, atan2f(face.y, face.x), dt);
            return tb_wheels_of(0.0f, w, a->radius_px);
        }
        vd = vscale(dirs[best], best_sp);
    }
    /* Drive towards vd: turn, forward speed = its projection on the heading. The
     * forward motion itself (along the heading, which lags) must be free too. */
    float target = atan2f(vd.y, vd.x);
    float w = turn_rate(a, target, dt);
    float v = vlen(vd) * cosf(wrap_pi(target - a->heading_rad));
    float vmax = a->speed_px_s - a->radius_px * fabsf(w);
    v = clampf(v, 0.0f, vmax);
    if (v > 0.0f && !sda_free(ag, n, i, vscale(v2(cosf(a->heading_rad), sinf(a->heading_rad)), v)))
        v = 0.0f;
    return tb_wheels_of(v, w, a->radius_px);
}

/* ---------------------------------------------------------------- ROA (reconstruction) */
/* Robots in conflict turn their headings reciprocally, in the same rotational sense
 * (clockwise, to their right), until the conflict clears; then they hold that heading
 * until the straight line to the goal is conflict-free again. st->mode[i]: 0 = going to
 * the goal, 1 = turning, 2 = holding. While turning the robot pivots on an arc
 * (forward speed TB_ROA_TURN_FRACTION * speed). */
static nspp_wheels roa_step(tb_baseline_state *st, const tb_agent *ag, int n, int i, float dt)
{
    const tb_agent *a = &ag[i];
    nspp_vec pref = pref_velocity(a, dt);
    if (vlen(pref) < TB_EPS)
        return tb_wheels_of(0.0f, 0.0f, a->radius_px);
    float goal_heading = atan2f(pref.y, pref.x);
    if (first_conflict(ag, n, i, heading_velocity(a, goal_heading)) < 0) {
        st->mode[i] = 0;
        return drive_velocity(a, pref, dt);
    }
    if (st->mode[i] == 0)
        st->mode[i] = 1;
    if (first_conflict(ag, n, i, heading_velocity(a, a->heading_rad)) < 0) {
        st->mode[i] = 2; /* cleared: hold the heading */
        return tb_wheels_of(a->speed_px_s, 0.0f, a->radius_px);
    }
    st->mode[i] = 1;
    float v = TB_ROA_TURN_FRACTION * a->speed_px_s;
    float w = -(a->speed_px_s - v) / a->radius_px;
    return tb_wheels_of(v, w, a->radius_px);
}

/* ---------------------------------------------------------------- ORCA */
int tb_orca_halfplanes(const tb_agent *ag, int n, int i, float dt, tb_halfplane *out)
{
    const tb_agent *a = &ag[i];
    int m = 0;
    for (int j = 0; j < n; j++) {
        if (j == i)
            continue;
        const tb_agent *b = &ag[j];
        /* Parked robots are static disks, movers do not avoid: this robot takes all the
         * responsibility. */
        float share = (b->arrived || b->mover) ? 1.0f : 0.5f;
        float tau = b->arrived ? TB_ORCA_TAU_STATIC_S : TB_ORCA_TAU_S;
        nspp_vec va = a->vel;
        nspp_vec vb = b->arrived ? v2(0.0f, 0.0f) : b->vel;
        nspp_vec p = vsub(b->pos, a->pos);   /* relative position */
        nspp_vec v = vsub(va, vb);           /* relative velocity */
        float r = a->radius_px + b->radius_px + 2.0f * TB_ORCA_MARGIN_PX;
        float pp = vdot(p, p);
        /* Ignore robots that cannot be reached within the horizon. */
        float reach = (a->speed_px_s + b->speed_px_s) * tau + r;
        if (pp > reach * reach)
            continue;
        nspp_vec u, nrm;
        if (pp > r * r) {
            float inv_tau = 1.0f / tau;
            nspp_vec w = vsub(v, vscale(p, inv_tau)); /* from the cut-off centre */
            float ww = vdot(w, w);
            float wp = vdot(w, p);
            if (wp < 0.0f && wp * wp > r * r * ww) {
                /* Project on the cut-off circle. */
                float wl = sqrtf(ww);
                nspp_vec uw = wl > TB_EPS ? vscale(w, 1.0f / wl) : vscale(p, -1.0f / sqrtf(pp));
                nrm = uw;
                u = vscale(uw, r * inv_tau - wl);
            } else {
                /* Project on the nearer leg of the cone. */
                float leg = sqrtf(pp - r * r);
                nspp_vec dir;
                if (vdet(p, w) > 0.0f) /* left leg: p turned counter-clockwise */
                    dir = vscale(v2(p.x * leg - p.y * r, p.x * r + p.y * leg), 1.0f / pp);
                else /* right leg: p turned clockwise */
                    dir = vscale(v2(p.x * leg + p.y * r, -p.x * r + p.y * leg), 1.0f / pp);
                nspp_vec closest = vscale(dir, vdot(v, dir));
                u = vsub(closest, v);
                nrm = v2(-dir.y, dir.x); /* perpendicular, pointing away from p */
                if (vdot(nrm, p) > 0.0f)
                    nrm = vscale(nrm, -1.0f);
            }
        } else {
            /* Already overlapping: separate within one tick. */
            float inv_dt = 1.0f / dt;
            nspp_vec w = vsub(v, vscale(p, inv_dt));
            float wl = vlen(w);
            nspp_vec uw = wl > TB_EPS ? vscale(w, 1.0f / wl) : v2(1.0f, 0.0f);
            nrm = uw;
            u = vscale(uw, r * inv_dt - wl);
        }
        out[m].point = vadd(va, vscale(u, share));
        out[m].normal = nrm;
        m++;
    }
    return m;
}

static float hp_violation(const tb_halfplane *h, nspp_vec v)
{
    return -vdot(vsub(v, h->point), h->normal); /* > 0: outside */
}

/* 1-D LP on the boundary of half-plane i, restricted by half-planes 0..i-1 and the
 * speed circle. Optimises towards `opt` (a point) or along `opt` (a direction). */
static bool lp1(const tb_halfplane *h, int i, float radius, nspp_vec opt, bool dir_opt,
                nspp_vec *res)
{
    nspp_vec P = h[i].point;
    nspp_vec d = v2(-h[i].normal.y, h[i].normal.x); /* boundary direction */
    float pd = vdot(P, d);
    float disc = pd * pd + radius * radius - vdot(P, P);
    if (disc < 0.0f)
        return false; /* the boundary misses the speed circle */
    float sq = sqrtf(disc);
    float tl = -pd - sq, tr = -pd + sq;
    for (int j = 0; j < i; j++) {
        float den = vdot(d, h[j].normal);
        float num = vdot(vsub(h[j].point, P), h[j].normal);
        if (fabsf(den) < TB_EPS) {
            if (num > TB_EPS)
                return false; /* parallel and entirely outside j */
            continue;
        }
        float t = num / den;
        if (den > 0.0f)
            tl = tl > t ? tl : t;
        else
            tr = tr < t ? tr : t;
        if (tl > tr)
            return false;
    }
    float t;
    if (dir_opt)
        t = vdot(opt, d) > 0.0f ? tr : tl;
    else
        t = clampf(vdot(vsub(opt, P), d), tl, tr);
    *res = vadd(P, vscale(d, t));
    return true;
}

/* 2-D LP: the point of the speed disk closest to `opt` (or farthest along it) inside
 * every half-plane. Returns n on success, else the index of the first half-plane that
 * made it infeasible (*res then satisfies 0..index-1). */
static int lp2(const tb_halfplane *h, int n, float radius, nspp_vec opt, bool dir_opt,
               nspp_vec *res)
{
    if (dir_opt)
        *res = vscale(opt, radius);
    else if (vdot(opt, opt) > radius * radius)
        *res = vscale(opt, radius / vlen(opt));
    else
        *res = opt;
    for (int i = 0; i < n; i++) {
        if (hp_violation(&h[i], *res) > 0.0f) {
            nspp_vec keep = *res;
            if (!lp1(h, i, radius, opt, dir_opt, res)) {
                *res = keep;
                return i;
            }
        }
    }
    return n;
}

/* 3-D LP fallback: minimise the largest violation over the half-planes from `begin`
 * on, keeping the order of the earlier ones (van den Berg et al. §5.2). */
static void lp3(const tb_halfplane *h, int n, int n_hard, int begin, float radius, nspp_vec *res)
{
    float dist = 0.0f;
    tb_halfplane proj[TB_ORCA_MAX_ALL_LINES];
    for (int i = begin; i < n; i++) {
        if (hp_violation(&h[i], *res) <= dist)
            continue;
        /* Hard lines stay as they are; the others become bisectors with line i. */
        int m = 0;
        for (int j = 0; j < n_hard; j++)
            proj[m++] = h[j];
        for (int j = n_hard; j < i; j++) {
            /* Points where j's violation equals i's: v.(n_j - n_i) >= P_j.n_j - P_i.n_i */
            nspp_vec mm = vsub(h[j].normal, h[i].normal);
            float ml = vlen(mm);
            if (ml < TB_EPS)
                continue; /* same direction: i is the binding one here */
            float c = vdot(h[j].point, h[j].normal) - vdot(h[i].point, h[i].normal);
            proj[m].normal = vscale(mm, 1.0f / ml);
            proj[m].point = vscale(mm, c / (ml * ml));
            m++;
        }
        nspp_vec keep = *res;
        if (lp2(proj, m, radius, h[i].normal, true, res) < m)
            *res = keep; /* numerical trouble: keep the previous answer */
        dist = hp_violation(&h[i], *res);
    }
}

int tb_orca_solve(const tb_halfplane *h, int n, float vmax, nspp_vec pref, nspp_vec *out)
{
    if (n > TB_ORCA_MAX_LINES)
        n = TB_ORCA_MAX_LINES;
    int fail = lp2(h, n, vmax, pref, false, out);
    if (fail < n) {
        lp3(h, n, 0, fail, vmax, out);
        return 1;
    }
    return 0;
}

int tb_orca_solve_hard(const tb_halfplane *h, int n, int n_hard, float vmax, nspp_vec pref, nspp_vec *out)
{
    if (n > TB_ORCA_MAX_ALL_LINES)
        n = TB_ORCA_MAX_ALL_LINES;
    if (n_hard > n)
        n_hard = n;
    int fail = lp2(h, n, vmax, pref, false, out);
    if (fail < n) {
        if (fail < n_hard) {
            /* Only rounding can make the obstacle lines fail (zero is in all of them). */
            *out = v2(0.0f, 0.0f);
            fail = n_hard;
        }
        lp3(h, n, n_hard, fail, vmax, out);
        return 1;
    }
    return 0;
}

/* ORCA on a differential drive: the controlled point P_i = pos + D h lies D =
 * TB_ORCA_OFFSET * radius ahead of the axle centre on the heading h. Its velocity
 * v h + D w h_perp can be set exactly (v = u.h, w = u.h_perp / D: feedback
 * linearisation), so P is a holonomic agent and ORCA runs on the disks of radius r + D
 * around every P (they contain the robots' bodies), with every agent's previous ORCA
 * velocity as its current one (reciprocity holds up to physics). The wheel limits
 * |u.h| + (l / D)|u.h_perp| <= speed are four more half-planes. P aims at goal + D u_g
 * (u_g: the unit vector from the body to its goal), so the body ends on the goal.
 * Deadlocks (the symmetric circle jams ORCA) are broken by TB_ORCA_STUCK_*. */
static nspp_wheels orca_step(tb_baseline_state *st, const tb_agent *ag, int n, int i, float dt, nspp_vec wp,
                             bool final)
{
    const tb_agent *a = &ag[i];
    nspp_vec to_goal = vsub(a->goal, a->pos);
    float dist = vlen(to_goal);
    if (dist < TB_GOAL_EPS_PX)
        return tb_wheels_of(0.0f, 0.0f, a->radius_px);
    tb_agent pa[NSPP_MAX_ROBOTS + NSPP_MAX_MOVERS];
    for (int j = 0; j < n; j++) {
        pa[j] = ag[j];
        if (ag[j].mover)
            continue; /* a disk with its scripted velocity */
        float dj = TB_ORCA_OFFSET * ag[j].radius_px;
        pa[j].pos = vadd(ag[j].pos, vscale(v2(cosf(ag[j].heading_rad), sinf(ag[j].heading_rad)), dj));
        pa[j].radius_px = ag[j].radius_px + dj;
        pa[j].vel = st->tick == 0 ? ag[j].vel : v2(st->memo[j][0], st->memo[j][1]);
    }
    const float D = TB_ORCA_OFFSET * a->radius_px;
    /* On a route P aims at the next route point at full speed; on the last leg at the
     * goal as above, slowing so the last tick lands on it. */
    nspp_vec target = final ? vadd(a->goal, vscale(to_goal, D / dist)) : wp;
    nspp_vec d = vsub(target, pa[i].pos);
    float dl = vlen(d);
    float sp = a->speed_px_s;
    if (final && sp * dt > dl)
        sp = dl / dt;
    /* Deadlock breaker: while the robot has been slow far from its goal, its preferred
     * velocity turns further to the right, up to TB_ORCA_STUCK_MAX_RAD. */
    float stuck = st->memo[i][2];
    float extra = stuck * TB_ORCA_STUCK_RATE;
    if (extra > TB_ORCA_STUCK_MAX_RAD)
        extra = TB_ORCA_STUCK_MAX_RAD;
    if (dist < TB_ORCA_STUCK_NEAR * a->radius_px)
        extra = 0.0f; /* close to the goal: straight in */
    nspp_vec pref = dl > TB_EPS ? vrot(vscale(d, sp / dl), bias_rad(i) - extra) : v2(0.0f, 0.0f);

    /* Static obstacles first, as hard lines, for P's disk (it contains the body). */
    tb_halfplane hp[TB_ORCA_MAX_ALL_LINES];
    int n_obst = 0;
    if (st->ext && st->ext->n_edges > 0)
        n_obst = tb_orca_obstacle_halfplanes(pa[i].pos, pa[i].vel, pa[i].radius_px + TB_ORCA_OBST_MARGIN_PX,
                                             a->speed_px_s, TB_ORCA_TAU_OBST_S, st->ext->edges, st->ext->n_edges,
                                             hp, TB_ORCA_MAX_OBST_LINES);
    int m = n_obst + tb_orca_halfplanes(pa, n, i, dt, hp + n_obst);
    nspp_vec h = v2(cosf(a->heading_rad), sinf(a->heading_rad));
    nspp_vec hn = v2(-h.y, h.x);
    const float k = a->radius_px / D;
    for (int sx = -1; sx <= 1; sx += 2)
        for (int sy = -1; sy <= 1; sy += 2) {
            /* u . c <= speed with c = sx h + sy k h_perp */
            nspp_vec c = vadd(vscale(h, (float)sx), vscale(hn, (float)sy * k));
            float cc = vdot(c, c);
            hp[m].point = vscale(c, a->speed_px_s / cc);
            hp[m].normal = vscale(c, -1.0f / sqrtf(cc));
            m++;
        }
    nspp_vec u;
    if (n_obst > 0)
        tb_orca_solve_hard(hp, m, n_obst, a->speed_px_s, pref, &u);
    else
        tb_orca_solve(hp, m, a->speed_px_s, pref, &u);
    float v = vdot(u, h);
    float w = vdot(u, hn) / D;
    /* The fallback LP may trade the wheel limits: scale back (same direction). */
    float need = fabsf(v) + a->radius_px * fabsf(w);
    if (need > a->speed_px_s) {
        v *= a->speed_px_s / need;
        w *= a->speed_px_s / need;
        u = vscale(u, a->speed_px_s / need);
    }
    st->memo[i][0] = u.x;
    st->memo[i][1] = u.y;
    if (vlen(u) < TB_ORCA_STUCK_FRACTION * a->speed_px_s && dist >= TB_ORCA_STUCK_NEAR * a->radius_px)
        st->memo[i][2] = stuck + dt;
    else
        st->memo[i][2] = stuck > TB_ORCA_STUCK_DECAY * dt ? stuck - TB_ORCA_STUCK_DECAY * dt : 0.0f;
    return tb_wheels_of(v, w, a->radius_px);
}

/* ---------------------------------------------------------------- dispatch */
/* WHCA without a map (unit tests on free space): a rectangle round every start and
 * goal, 8 radii wider (room to pass a robot parked on the way), no obstacle. */
static int whca_free_space(tb_baseline_state *st, const tb_agent *ag, int n)
{
    static const nspp_map empty; /* shape and obstacles only; bounds set below */
    float lo_x = 1e30f, lo_y = 1e30f, hi_x = -1e30f, hi_y = -1e30f, rad[NSPP_MAX_ROBOTS] = {0};
    for (int i = 0; i < n; i++) {
        const float r = 8.0f * ag[i].radius_px;
        lo_x = fminf(lo_x, fminf(ag[i].pos.x, ag[i].goal.x) - r);
        lo_y = fminf(lo_y, fminf(ag[i].pos.y, ag[i].goal.y) - r);
        hi_x = fmaxf(hi_x, fmaxf(ag[i].pos.x, ag[i].goal.x) + r);
        hi_y = fmaxf(hi_y, fmaxf(ag[i].pos.y, ag[i].goal.y) + r);
        rad[i] = ag[i].radius_px;
    }
    nspp_map map = empty;
    map.bounds = (nspp_rect){(int32_t)floorf(lo_x), (int32_t)floorf(lo_y), (int32_t)ceilf(hi_x),
                             (int32_t)ceilf(hi_y)};
    tb_baseline_world w = {&map, 2.0f, 4, TB_METHOD_WHCA};
    char err[160];
    return tb_baseline_set_map(st, &w, rad, n, err, sizeof err); /* copies the map */
}

void tb_baseline_step(tb_method m, tb_baseline_state *st, const tb_agent *agents, int n,
                      float dt, nspp_wheels *out)
{
    if (m == TB_METHOD_WHCA) {
        if (!st->ext && whca_free_space(st, agents, n) != 0) {
            for (int i = 0; i < n; i++)
                out[i].vl = out[i].vr = 0.0f;
            st->tick++;
            return;
        }
        for (int k = 0; k < st->ext->n_movers; k++)
            tb_mover_advance(&st->ext->movers[k], dt);
        tb_whca_step(st->ext, agents, n, dt, out);
        st->ext->time_s += dt;
        st->tick++;
        return;
    }
    /* Movers first (as the fleet does); the robots see them as moving disks after
     * their own entries. */
    tb_agent all[NSPP_MAX_ROBOTS + NSPP_MAX_MOVERS];
    nspp_vec wp[NSPP_MAX_ROBOTS];
    bool final[NSPP_MAX_ROBOTS];
    const int nm = st->ext ? st->ext->n_movers : 0;
    for (int i = 0; i < n; i++) {
        all[i] = agents[i];
        all[i].mover = false; /* robots (callers need not set it) */
        wp[i] = agents[i].goal;
        final[i] = true;
    }
    for (int k = 0; k < nm; k++) {
        tb_mover *mv = &st->ext->movers[k];
        tb_mover_advance(mv, dt);
        tb_agent *b = &all[n + k];
        memset(b, 0, sizeof *b);
        b->pos = b->goal = mv->pos;
        b->vel = mv->vel;
        b->heading_rad = atan2f(mv->vel.y, mv->vel.x);
        b->radius_px = mv->def.radius_px;
        b->speed_px_s = mv->def.speed_px_s;
        b->mover = true;
    }
    /* On a map with obstacles the goal direction of SDA and ROA is the next point of the
     * robot's global route (their conflict rules then act locally, as on the circle). */
    if (st->ext && st->ext->routes) {
        for (int i = 0; i < n; i++) {
            if (!agents[i].arrived) {
                /* ORCA steers the point TB_ORCA_OFFSET radii ahead of the axle: its route
                 * starts there and is planned for that point's larger disk. */
                tb_agent from = agents[i];
                if (m == TB_METHOD_ORCA) {
                    const float dj = TB_ORCA_OFFSET * from.radius_px;
                    from.pos = vadd(from.pos, vscale(v2(cosf(from.heading_rad), sinf(from.heading_rad)), dj));
                }
                wp[i] = tb_route_target(st->ext, i, &from, agents, n, TB_ROUTE_REACH_PX, &final[i]);
            }
            if (m != TB_METHOD_ORCA)
                all[i].goal = wp[i];
        }
    }
    const tb_agent *ag = all;
    const int na = n + nm;
    for (int i = 0; i < n; i++) {
        if (agents[i].arrived) {
            out[i].vl = out[i].vr = 0.0f;
            continue;
        }
        switch (m) {
        case TB_METHOD_SDA: out[i] = sda_step(ag, na, i, dt); break;
        case TB_METHOD_ROA: out[i] = roa_step(st, ag, na, i, dt); break;
        case TB_METHOD_ORCA: out[i] = orca_step(st, ag, na, i, dt, wp[i], final[i]); break;
        default: out[i] = drive_velocity(&ag[i], pref_velocity(&ag[i], dt), dt); break;
        }
    }
    if (st->ext)
        st->ext->time_s += dt;
    st->tick++;
}
