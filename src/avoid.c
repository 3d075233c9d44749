/* Sector avoidance, paper §3.4 Eq. 6 (see include/nspp/avoid.h). */
#include <math.h>

#include <nspp/avoid.h>

#include "nspp_math.h"

nspp_avoid_def nspp_avoid_def_default(void)
{
    nspp_avoid_def d;
    d.sector_h = 4.5f;
    d.sector_deg = 45.0f;
    d.corridor_margin_px = 4.0f;
    d.paper_strict = false;
    d.speed_scaling = NSPP_AGENT_SPEED_SCALING != 0;
    d.priority_mode = NSPP_AGENT_SPEED_SCALING ? NSPP_AVOID_DEFAULT_MODE : NSPP_PRIORITY_PATH;
    d.predict_s = 1.0f;
    d.give_way_s = 0.0f;
    d.contact_s = 0.5f;
    d.clear_px = 3.0f;
    d.hold_s = 0.5f;
    return d;
}

nspp_status nspp_avoid_def_validate(const nspp_avoid_def *def)
{
    NSPP_ASSERT(def != NULL);
    /* Paper §3.4: "4 <= h" and Theta "larger than 30 degrees" (30 itself is the value
     * the paper names as its choice, so it is allowed). Written so NaN fails. */
    if (!(def->sector_h >= 4.0f && def->sector_h < 1e6f))
        return NSPP_ERR_INVALID;
    if (!(def->sector_deg >= 30.0f && def->sector_deg < 180.0f))
        return NSPP_ERR_INVALID;
    if (!(def->corridor_margin_px >= 0.0f && def->corridor_margin_px < 1e6f))
        return NSPP_ERR_INVALID;
#if NSPP_AGENT_SPEED_SCALING /* without it the speed-scaling fields are unused */
    if (def->priority_mode != NSPP_PRIORITY_PATH && def->priority_mode != NSPP_PRIORITY_MOVING)
        return NSPP_ERR_INVALID;
    if (!(def->predict_s >= 0.0f && def->predict_s <= 60.0f) || !(def->give_way_s >= 0.0f && def->give_way_s <= 60.0f) || !(def->contact_s >= 0.0f && def->contact_s <= 60.0f) ||
        !(def->clear_px >= 0.0f && def->clear_px < 1e6f) || !(def->hold_s >= 0.0f && def->hold_s < 1e6f))
        return NSPP_ERR_INVALID;
#endif
    return NSPP_OK;
}

nspp_avoid_reason nspp_avoid_classify(const nspp_avoid_def *def, const nspp_avoid_agent *self,
                                      const nspp_avoid_agent *other)
{
    NSPP_ASSERT(def != NULL && self != NULL && other != NULL);
    const float dx = other->pos.x - self->pos.x, dy = other->pos.y - self->pos.y;
    const float dist = sqrtf(dx * dx + dy * dy);
    const float reach = def->sector_h * self->radius_px; /* R_j = h L_j */
    if (!(dist < reach))
        return NSPP_AVOID_NONE;
    float c, s;
    nspp_sincosf(self->heading_rad, &s, &c);
    const float along = dx * c + dy * s;  /* offset along the heading */
    const float across = -dx * s + dy * c; /* offset across it */

    /* Eq. 6: |G_jn| < Theta_j, G the turn that would face robot n. On top of each other
     * (dist 0) the direction is undefined: that is inside any sector. */
    const float g = dist > 0.0f ? nspp_atan2f(across, along) : 0.0f;
    const float theta = def->sector_deg * (NSPP_PI / 180.0f);
    if (fabsf(g) < theta)
        return NSPP_AVOID_SECTOR;

    /* Forward corridor as wide as both bodies plus a margin, 0 ... R_j ahead: the sector
     * misses robots closing in from the side (docs/paper.md#side-corridor). */
    if (!def->paper_strict) {
        const float half_width = self->radius_px + other->radius_px + def->corridor_margin_px;
        if (along >= 0.0f && along <= reach && fabsf(across) < half_width)
            return NSPP_AVOID_CORRIDOR;
    }
    return NSPP_AVOID_NONE;
}

bool nspp_avoid_must_stop(const nspp_avoid_def *def, const nspp_avoid_agent *self, const nspp_avoid_agent *others,
                          int n, int *cause, nspp_avoid_reason *why)
{
    NSPP_ASSERT(def != NULL && self != NULL);
    NSPP_ASSERT(others != NULL || n <= 0);
    int best = -1;
    float best_d2 = 0.0f;
    nspp_avoid_reason best_why = NSPP_AVOID_NONE;
    for (int k = 0; k < n; k++) {
        /* Only lower path priority (larger number) stops a robot (§3.4). */
        if (others[k].priority <= self->priority)
            continue;
        const nspp_avoid_reason r = nspp_avoid_classify(def, self, &others[k]);
        if (r == NSPP_AVOID_NONE)
            continue;
        const float dx = others[k].pos.x - self->pos.x, dy = others[k].pos.y - self->pos.y;
        const float d2 = dx * dx + dy * dy;
        if (best < 0 || d2 < best_d2) {
            best = k;
            best_d2 = d2;
            best_why = r;
        }
    }
    if (cause != NULL)
        *cause = best;
    if (why != NULL)
        *why = best_why;
    return best >= 0;
}

/* Smallest surface gap over [0, T] between self at s x its velocity and o, and the gap now. */
static float gap_min(const nspp_avoid_motion *self, float s, const nspp_avoid_motion *o, float T, float *gap0)
{
    const float px = self->pos.x - o->pos.x, py = self->pos.y - o->pos.y;
    const float vx = s * self->vel.x - o->vel.x, vy = s * self->vel.y - o->vel.y;
    const float rr = self->radius_px + o->radius_px;
    *gap0 = sqrtf(px * px + py * py) - rr;
    const float vv = vx * vx + vy * vy;
    /* Time of closest approach of the straight-line motions, clamped to the horizon. */
    float t = vv > 0.0f ? -(px * vx + py * vy) / vv : 0.0f;
    t = nspp_minf(T, nspp_maxf(0.0f, t));
    const float qx = px + vx * t, qy = py + vy * t;
    return sqrtf(qx * qx + qy * qy) - rr;
}

float nspp_avoid_speed_margin(const nspp_avoid_motion *self, float s, const nspp_avoid_motion *other, float horizon_s,
                              float clear_px)
{
    NSPP_ASSERT(self != NULL && other != NULL);
    float g0;
    const float g = gap_min(self, s, other, horizon_s, &g0);
    /* Outside its predicted disk all along, or already inside and not closing in. */
    return g - nspp_minf(clear_px, g0);
}

float nspp_avoid_speed_scale(const nspp_avoid_motion *self, const nspp_avoid_motion *others, int n, float horizon_s,
                             float clear_px)
{
    NSPP_ASSERT(self != NULL);
    NSPP_ASSERT(others != NULL || n <= 0);
    for (int step = NSPP_AVOID_SPEED_STEPS; step > 0; step--) {
        const float s = (float)step / (float)NSPP_AVOID_SPEED_STEPS;
        bool ok = true;
        for (int k = 0; k < n && ok; k++)
            ok = nspp_avoid_speed_margin(self, s, &others[k], horizon_s, clear_px) >= -NSPP_AVOID_CLOSE_EPS_PX;
        if (ok)
            return s;
    }
    return 0.0f;
}
