/* Wheel-speed law, paper §3.3 (see include/nspp/control.h). */
#include <math.h>

#include <nspp/control.h>

#include "nspp_math.h"

/* Half-turns below this use the series of sin(x)/x (error < 1e-13). */
#define CONTROL_SMALL_TURN 1e-3f

nspp_control_def nspp_control_def_default(void)
{
    nspp_control_def d;
    d.k_rho_rotate = 0.0f;
    d.k_alpha_rotate = 1.0f;
    d.k_rho_forward = 1.0f;
    d.k_alpha_forward = 0.01f;
    d.alpha_switch_rad = 0.03f;
    d.half_axle_px = 20.0f;
    d.stop_px = 0.01f;
    d.tick_gain = 1.0f;
    /* docs/paper.md#steer-while-driving: off by default (measured, not kept). */
    d.alpha_drive_rad = 0.0f;
    d.paper_strict = false;
    return d;
}

float nspp_control_wrap_angle(float a)
{
    const float two_pi = 2.0f * NSPP_PI;
    if (!(fabsf(a) < 1e6f))
        return a; /* non-finite or absurd: leave it to the caller's checks */
    while (a > NSPP_PI)
        a -= two_pi;
    while (a <= -NSPP_PI)
        a += two_pi;
    return a;
}

nspp_polar nspp_control_polar(nspp_vec pos, float heading_rad, nspp_vec target)
{
    nspp_polar p;
    const float dx = target.x - pos.x, dy = target.y - pos.y;
    p.rho = sqrtf(dx * dx + dy * dy);
    /* At the point itself the direction is undefined: call the error zero. */
    p.alpha = p.rho > 0.0f ? nspp_control_wrap_angle(nspp_atan2f(dy, dx) - heading_rad) : 0.0f;
    p.beta = nspp_control_wrap_angle(-heading_rad - p.alpha);
    return p;
}

#if NSPP_CONTROL_STEER
/* Forward mode that steers (docs/paper.md#steer-while-driving): the tick turns by
 * tick_gain x alpha and drives at speed x cos(alpha), at most tick_gain x rho, within
 * |vr| + |vl| <= 2 speed. A constant wheel-gain error turns a straight drive by a fixed
 * rate; this corrects it every tick instead of letting it grow to the switch and turn in
 * place (which, with unequal gains, also translates). */
static void steer_forward(const nspp_control_def *def, nspp_polar pc, float dir, float speed_px_s, float dt,
                          nspp_wheels *out)
{
    const float l = def->half_axle_px;
    const float om = def->tick_gain * pc.alpha / dt;
    const float v = dir * speed_px_s * nspp_maxf(0.0f, nspp_cosf(pc.alpha));
    float wr = v + l * om, wl = v - l * om;
    const float sum = fabsf(wr) + fabsf(wl);
    float scale = sum > 2.0f * speed_px_s ? 2.0f * speed_px_s / sum : 1.0f;
    const float travel = fabsf(v) * scale * dt;
    if (travel > def->tick_gain * pc.rho)
        scale *= def->tick_gain * pc.rho / travel;
    out->vr = wr * scale;
    out->vl = wl * scale;
}

/* The mode switch with hysteresis: a robot already driving keeps driving up to
 * alpha_drive_rad when that is wider than the switch. */
static bool steer_rotates(const nspp_control_def *def, nspp_control_mode prev, float alpha)
{
    float lim = def->alpha_switch_rad;
    if (prev == NSPP_CONTROL_FORWARD && !def->paper_strict)
        lim = nspp_maxf(lim, def->alpha_drive_rad);
    return fabsf(alpha) > lim;
}

static bool steers(const nspp_control_def *def)
{
    return !def->paper_strict && def->alpha_drive_rad > def->alpha_switch_rad;
}

static float tick_gain(const nspp_control_def *def)
{
    return def->tick_gain;
}
#else
static void steer_forward(const nspp_control_def *def, nspp_polar pc, float dir, float speed_px_s, float dt,
                          nspp_wheels *out)
{
    (void)def;
    (void)pc;
    (void)dir;
    (void)speed_px_s;
    (void)dt;
    (void)out;
}

static bool steer_rotates(const nspp_control_def *def, nspp_control_mode prev, float alpha)
{
    (void)prev;
    return fabsf(alpha) > def->alpha_switch_rad;
}

static bool steers(const nspp_control_def *def)
{
    (void)def;
    return false;
}

static float tick_gain(const nspp_control_def *def)
{
    (void)def;
    return 1.0f;
}
#endif

nspp_control_mode nspp_control_wheel_speeds(const nspp_control_def *def, nspp_vec pos, float heading_rad,
                                            nspp_vec target, float speed_px_s, float dt, nspp_wheels *out)
{
    return nspp_control_steer(def, NSPP_CONTROL_STOP, pos, heading_rad, target, speed_px_s, dt, out);
}

nspp_control_mode nspp_control_steer(const nspp_control_def *def, nspp_control_mode prev, nspp_vec pos,
                                     float heading_rad, nspp_vec target, float speed_px_s, float dt,
                                     nspp_wheels *out)
{
    NSPP_ASSERT(def != NULL);
    NSPP_ASSERT(out != NULL);
    nspp_polar pc = nspp_control_polar(pos, heading_rad, target);
    const float l = def->half_axle_px;
    out->vl = 0.0f;
    out->vr = 0.0f;
    if (pc.rho < def->stop_px)
        return NSPP_CONTROL_STOP;

    /* A point just passed (a late pose, a wheel faster than told) is backed onto, not
     * turned round to: turning at a point flips alpha by pi every tick a late pose
     * crosses it (docs/paper.md#steer-while-driving). */
    float dir = 1.0f;
    const bool steer = steers(def) && dt > 0.0f;
    if (steer && fabsf(pc.alpha) > 0.5f * NSPP_PI && pc.rho <= 2.0f * speed_px_s * dt) {
        pc.alpha = nspp_control_wrap_angle(pc.alpha - NSPP_PI);
        dir = -1.0f;
    }
    /* Mode switch of §3.3: rotate while the point is off the heading. */
    const bool rotate = steer_rotates(def, prev, pc.alpha);
    if (!rotate && steer) {
        steer_forward(def, pc, dir, speed_px_s, dt, out);
        return NSPP_CONTROL_FORWARD;
    }
    const float k_rho = rotate ? def->k_rho_rotate : def->k_rho_forward;
    const float k_alpha = rotate ? def->k_alpha_rotate : def->k_alpha_forward;

    /* u1 = k_rho rho, u2 = k_alpha alpha; wheels from Eq. 2-3. */
    const float u1 = k_rho * pc.rho;
    const float u2 = k_alpha * pc.alpha;
    const float vr = u1 + l * u2;
    const float vl = u1 - l * u2;
    const float sum = fabsf(vr) + fabsf(vl);
    if (!(sum > 0.0f))
        return rotate ? NSPP_CONTROL_ROTATE : NSPP_CONTROL_FORWARD;

    /* Eq. 4-5 normalise |vr| + |vl| to k. Literally that is a forward speed of k/2
     * (docs/paper.md#forward-speed): by default k = 2 * speed, so the forward speed is
     * `speed`. */
    const float k = def->paper_strict ? speed_px_s : 2.0f * speed_px_s;
    float wr = k * vr / sum;
    float wl = k * vl / sum;

    if (!def->paper_strict && dt > 0.0f) {
        /* A tick must neither turn past alpha = 0 nor drive past the point, or the robot
         * flips around the +-0.03 band forever (docs/paper.md#no-overshoot). */
        const float turn = fabsf(wr - wl) / (2.0f * l) * dt;
        const float travel = fabsf(wr + wl) * 0.5f * dt;
        const float g = tick_gain(def);
        float scale = 1.0f;
        if (turn > g * fabsf(pc.alpha))
            scale = g * fabsf(pc.alpha) / turn;
        if (travel * scale > g * pc.rho)
            scale = g * pc.rho / travel;
        wr *= scale;
        wl *= scale;
    }
    out->vr = wr;
    out->vl = wl;
    return rotate ? NSPP_CONTROL_ROTATE : NSPP_CONTROL_FORWARD;
}

void nspp_control_integrate(nspp_vec *pos, float *heading_rad, nspp_wheels w, float half_axle_px, float dt)
{
    NSPP_ASSERT(pos != NULL);
    NSPP_ASSERT(heading_rad != NULL);
    const float v = 0.5f * (w.vr + w.vl);
    const float om = (w.vr - w.vl) / (2.0f * half_axle_px);
    const float h0 = *heading_rad;
    const float dh = om * dt;
    /* Exact arc, written as a chord of length v dt sinc(dh/2) along h0 + dh/2: the
     * textbook r (sin(h0 + dh) - sin h0) form cancels to zero in float when dh is below
     * an ulp of h0 (a nearly straight forward-mode tick). */
    const float half = 0.5f * dh;
    const float sinc = fabsf(half) < CONTROL_SMALL_TURN ? 1.0f - half * half / 6.0f : nspp_sinf(half) / half;
    const float chord = v * dt * sinc;
    float s, c;
    nspp_sincosf(h0 + half, &s, &c);
    pos->x += chord * c;
    pos->y += chord * s;
    *heading_rad = nspp_control_wrap_angle(h0 + dh);
}
