#include "check.h"
#include <math.h>
#include <stdio.h>

#include <nspp/control.h>

#define TICK 0.038f
#define SPEED 100.0f

static nspp_vec V(float x, float y)
{
    nspp_vec v = {x, y};
    return v;
}

static void test_control_defaults_are_the_papers(void **state)
{
    (void)state;
    const nspp_control_def d = nspp_control_def_default();
    assert_float_equal(d.k_rho_rotate, 0.0f, 0.0f);
    assert_float_equal(d.k_alpha_rotate, 1.0f, 0.0f);
    assert_float_equal(d.k_rho_forward, 1.0f, 0.0f);
    assert_float_equal(d.k_alpha_forward, 0.01f, 0.0f);
    assert_float_equal(d.alpha_switch_rad, 0.03f, 0.0f);
    assert_float_equal(d.half_axle_px, 20.0f, 0.0f);
    assert_float_equal(d.tick_gain, 1.0f, 0.0f);
    assert_float_equal(d.alpha_drive_rad, 0.0f, 0.0f);
    assert_false(d.paper_strict);
}

static void test_control_wrap_angle_half_open(void **state)
{
    (void)state;
    assert_float_equal(nspp_control_wrap_angle(NSPP_PI), NSPP_PI, 1e-6f);
    assert_float_equal(nspp_control_wrap_angle(-NSPP_PI), NSPP_PI, 1e-6f);
    assert_float_equal(nspp_control_wrap_angle(3.0f * NSPP_PI), NSPP_PI, 1e-5f);
    assert_float_equal(nspp_control_wrap_angle(0.25f + 4.0f * NSPP_PI), 0.25f, 1e-5f);
    assert_float_equal(nspp_control_wrap_angle(-0.25f - 2.0f * NSPP_PI), -0.25f, 1e-5f);
    for (float a = -20.0f; a < 20.0f; a += 0.37f) {
        const float w = nspp_control_wrap_angle(a);
        assert_true(w > -NSPP_PI && w <= NSPP_PI);
    }
}

static void test_control_polar_sign_convention(void **state)
{
    (void)state;
    /* Point on the +y side of a robot heading +x: positive alpha (turn towards +y). */
    nspp_polar p = nspp_control_polar(V(0, 0), 0.0f, V(0, 50));
    assert_float_equal(p.rho, 50.0f, 1e-4f);
    assert_float_equal(p.alpha, NSPP_PI / 2, 1e-5f);
    assert_float_equal(p.beta, -NSPP_PI / 2, 1e-5f);
    p = nspp_control_polar(V(10, 10), NSPP_PI / 2, V(10, 60));
    assert_float_equal(p.alpha, 0.0f, 1e-6f);
    p = nspp_control_polar(V(0, 0), 0.0f, V(0, -50));
    assert_float_equal(p.alpha, -NSPP_PI / 2, 1e-5f);
    /* Point straight behind: alpha = pi (the half-open end). */
    p = nspp_control_polar(V(0, 0), 0.0f, V(-30, 0));
    assert_float_equal(p.alpha, NSPP_PI, 1e-5f);
}

static void test_control_rotation_mode_turns_in_place_towards_alpha(void **state)
{
    (void)state;
    const nspp_control_def d = nspp_control_def_default();
    nspp_wheels w;
    /* Small dt: the overshoot limit does not bind. */
    nspp_control_mode m = nspp_control_wheel_speeds(&d, V(0, 0), 0.0f, V(0, 100), SPEED, 0.001f, &w);
    assert_int_equal(m, NSPP_CONTROL_ROTATE);
    assert_float_equal(w.vr, -w.vl, 1e-4f);
    assert_true(w.vr > 0.0f); /* w = (vr - vl) / 2l > 0: heading increases towards +y */
    assert_float_equal(fabsf(w.vr) + fabsf(w.vl), 2.0f * SPEED, 1e-3f);
    m = nspp_control_wheel_speeds(&d, V(0, 0), 0.0f, V(0, -100), SPEED, 0.001f, &w);
    assert_int_equal(m, NSPP_CONTROL_ROTATE);
    assert_true(w.vr < 0.0f && w.vl > 0.0f);
}

static void test_control_forward_mode_speed_is_the_robot_speed(void **state)
{
    (void)state;
    nspp_control_def d = nspp_control_def_default();
    d.alpha_drive_rad = 0.0f; /* the paper's forward law (steering: speed x cos alpha) */
    nspp_wheels w;
    /* alpha = +0.02: forward, slight left correction. */
    const nspp_vec t = V(400.0f * cosf(0.02f), 400.0f * sinf(0.02f));
    const nspp_control_mode m = nspp_control_wheel_speeds(&d, V(0, 0), 0.0f, t, SPEED, TICK, &w);
    assert_int_equal(m, NSPP_CONTROL_FORWARD);
    assert_true(w.vr > 0.0f && w.vl > 0.0f);
    assert_true(w.vr > w.vl);
    /* docs/paper.md#forward-speed: |vr| + |vl| = 2 k, so the forward speed (vr + vl)/2 is k. */
    assert_float_equal(fabsf(w.vr) + fabsf(w.vl), 2.0f * SPEED, 1e-3f);
    assert_float_equal(0.5f * (w.vr + w.vl), SPEED, 1e-3f);
}

static void test_control_strict_normalisation_halves_the_speed(void **state)
{
    (void)state;
    nspp_control_def d = nspp_control_def_default();
    d.paper_strict = true;
    nspp_wheels w;
    nspp_control_mode m = nspp_control_wheel_speeds(&d, V(0, 0), 0.0f, V(400, 0), SPEED, TICK, &w);
    assert_int_equal(m, NSPP_CONTROL_FORWARD);
    /* Eq. 4-5 literally: |vr| + |vl| = k, forward speed k / 2. */
    assert_float_equal(fabsf(w.vr) + fabsf(w.vl), SPEED, 1e-3f);
    assert_float_equal(0.5f * (w.vr + w.vl), 0.5f * SPEED, 1e-3f);
    m = nspp_control_wheel_speeds(&d, V(0, 0), 0.0f, V(0, 400), SPEED, TICK, &w);
    assert_int_equal(m, NSPP_CONTROL_ROTATE);
    assert_float_equal(w.vr, 0.5f * SPEED, 1e-3f);
    assert_float_equal(w.vl, -0.5f * SPEED, 1e-3f);
}

static void test_control_threshold_switch_at_003(void **state)
{
    (void)state;
    const nspp_control_def d = nspp_control_def_default();
    nspp_wheels w;
    const float r = 300.0f;
    for (int sgn = -1; sgn <= 1; sgn += 2) {
        const float in = (float)sgn * 0.0295f, out = (float)sgn * 0.0305f;
        assert_int_equal(nspp_control_wheel_speeds(&d, V(0, 0), 0.0f, V(r * cosf(in), r * sinf(in)), SPEED, TICK, &w),
                         NSPP_CONTROL_FORWARD);
        assert_int_equal(nspp_control_wheel_speeds(&d, V(0, 0), 0.0f, V(r * cosf(out), r * sinf(out)), SPEED, TICK, &w),
                         NSPP_CONTROL_ROTATE);
        assert_true((float)sgn * (w.vr - w.vl) > 0.0f);
    }
}

static void test_control_stop_at_target(void **state)
{
    (void)state;
    const nspp_control_def d = nspp_control_def_default();
    nspp_wheels w = {1, 1};
    assert_int_equal(nspp_control_wheel_speeds(&d, V(5, 5), 1.0f, V(5, 5), SPEED, TICK, &w), NSPP_CONTROL_STOP);
    assert_float_equal(w.vl, 0.0f, 0.0f);
    assert_float_equal(w.vr, 0.0f, 0.0f);
}

/* One tick of rotation at full rate is (2k / 2l) dt = 0.19 rad: it must be cut to |alpha|. */
static void test_control_rotation_never_overshoots(void **state)
{
    (void)state;
    const nspp_control_def d = nspp_control_def_default();
    for (int i = 0; i < 64; i++) {
        const float a = 0.031f + 0.05f * (float)i; /* 0.031 ... 3.18 rad, wrapped */
        const float alpha = nspp_control_wrap_angle(a);
        nspp_vec pos = V(0, 0);
        float h = 0.0f;
        const nspp_vec t = V(200.0f * cosf(alpha), 200.0f * sinf(alpha));
        float prev = fabsf(alpha);
        int ticks = 0;
        for (;;) {
            nspp_wheels w;
            const nspp_control_mode m = nspp_control_wheel_speeds(&d, pos, h, t, SPEED, TICK, &w);
            if (m != NSPP_CONTROL_ROTATE)
                break;
            nspp_control_integrate(&pos, &h, w, d.half_axle_px, TICK);
            const nspp_polar p = nspp_control_polar(pos, h, t);
            /* Same side or zero, and shrinking: no overshoot. */
            assert_true(p.alpha * alpha >= -1e-6f);
            assert_true(fabsf(p.alpha) < prev + 1e-6f);
            assert_float_equal(pos.x, 0.0f, 1e-4f);
            assert_float_equal(pos.y, 0.0f, 1e-4f);
            prev = fabsf(p.alpha);
            assert_true(++ticks < 40);
        }
        assert_true(prev <= d.alpha_switch_rad);
    }
}

/* Literal law at k = 100, l = 20, 38 ms: 0.095 rad per tick against a 0.06 rad band. */
static void test_control_strict_rotation_flips(void **state)
{
    (void)state;
    nspp_control_def d = nspp_control_def_default();
    d.paper_strict = true;
    nspp_vec pos = V(0, 0);
    float h = 0.0f;
    /* 0.13 -> 0.035 -> -0.06 -> 0.035 -> ...: never inside +-0.03. */
    const float a0 = 0.13f;
    const nspp_vec t = V(300.0f * cosf(a0), 300.0f * sinf(a0));
    int flips = 0;
    float last = a0;
    for (int k = 0; k < 50; k++) {
        nspp_wheels w;
        const nspp_control_mode m = nspp_control_wheel_speeds(&d, pos, h, t, SPEED, TICK, &w);
        assert_int_equal(m, NSPP_CONTROL_ROTATE); /* never reaches the band */
        nspp_control_integrate(&pos, &h, w, d.half_axle_px, TICK);
        const float a = nspp_control_polar(pos, h, t).alpha;
        if (a * last < 0.0f)
            flips++;
        last = a;
    }
    assert_true(flips > 40);
}

static void test_control_forward_never_passes_the_point(void **state)
{
    (void)state;
    const nspp_control_def d = nspp_control_def_default();
    nspp_wheels w;
    const nspp_control_mode m = nspp_control_wheel_speeds(&d, V(0, 0), 0.0f, V(2.0f, 0.0f), SPEED, TICK, &w);
    assert_int_equal(m, NSPP_CONTROL_FORWARD);
    assert_float_equal(0.5f * (w.vr + w.vl) * TICK, 2.0f, 1e-4f);
}

static void test_control_integrate_unicycle(void **state)
{
    (void)state;
    nspp_vec p = V(0, 0);
    float h = 0.0f;
    /* Straight. */
    nspp_wheels w = {50, 50};
    nspp_control_integrate(&p, &h, w, 20.0f, 1.0f);
    assert_float_equal(p.x, 50.0f, 1e-4f);
    assert_float_equal(p.y, 0.0f, 1e-4f);
    /* Quarter circle of radius v/w = 20 towards +y: w = (vr - vl)/2l. */
    p = V(0, 0);
    h = 0.0f;
    const float om = NSPP_PI / 2; /* rad/s */
    w.vl = (20.0f - 20.0f) * om;  /* inner wheel on the circle's centre line */
    w.vr = (20.0f + 20.0f) * om;  /* v = 20 w, radius 20 */
    nspp_control_integrate(&p, &h, w, 20.0f, 1.0f);
    assert_float_equal(h, NSPP_PI / 2, 1e-5f);
    assert_float_equal(p.x, 20.0f, 1e-3f);
    assert_float_equal(p.y, 20.0f, 1e-3f);
}

/* A forward tick with a turn below one ulp of the heading must still move the robot
 * (the r (sin(h + dh) - sin h) arc formula cancelled to zero and froze a robot 4 px
 * from its goal). */
static void test_control_regress_nearly_straight_tick_moves(void **state)
{
    (void)state;
    for (int i = 0; i < 200; i++) {
        nspp_vec p = V(103.97f, 101.32f);
        float h = -2.82f + 0.001f * (float)i;
        const float dw = 1e-5f * (float)(i + 1); /* w = dw / 40 rad/s: dh ~ 1e-8 ... 2e-6 rad */
        const nspp_wheels w = {100.0f - dw, 100.0f + dw};
        nspp_control_integrate(&p, &h, w, 20.0f, TICK);
        assert_float_equal(hypotf(p.x - 103.97f, p.y - 101.32f), 100.0f * TICK, 1e-3f);
    }
}

/* Drive to a point from 16 initial headings with the integrator. */
static int drive(const nspp_control_def *d, float h0, nspp_vec target, float tol, float *len, float *final_rho)
{
    nspp_vec p = V(100, 100);
    float h = h0;
    *len = 0.0f;
    for (int k = 0; k < 3000; k++) {
        nspp_wheels w;
        const nspp_polar pc = nspp_control_polar(p, h, target);
        if (pc.rho < tol) {
            *final_rho = pc.rho;
            return k;
        }
        nspp_control_wheel_speeds(d, p, h, target, SPEED, TICK, &w);
        const nspp_vec q = p;
        nspp_control_integrate(&p, &h, w, d->half_axle_px, TICK);
        *len += hypotf(p.x - q.x, p.y - q.y);
    }
    *final_rho = nspp_control_polar(p, h, target).rho;
    return -1;
}

static void test_control_arrives_from_every_heading(void **state)
{
    (void)state;
    const nspp_control_def d = nspp_control_def_default();
    nspp_control_def strict = d;
    strict.paper_strict = true;
    const nspp_vec t = V(400, 250);
    const float dist = hypotf(300.0f, 150.0f);
    int strict_ok = 0;
    for (int i = 0; i < 16; i++) {
        const float h0 = nspp_control_wrap_angle((float)i * NSPP_PI / 8.0f);
        float len, rho;
        const int ticks = drive(&d, h0, t, 0.5f, &len, &rho);
        assert_true(ticks > 0);
        /* Straight after one turn: ticks ~ dist / (k dt) + turn + a few. */
        assert_true(ticks < (int)(dist / (SPEED * TICK)) + 25);
        assert_true(len < dist + 2.0f);
        if (drive(&strict, h0, t, 2.0f, &len, &rho) > 0)
            strict_ok++;
    }
    printf("  control: fixed law arrived (rho < 0.5 px) from 16 of 16 headings; paper_strict (rho < 2 px within 3000 ticks) from %d of 16 headings\n", strict_ok);
}


/* The steering def the fault runs use (docs/faults.md#steer). */
static nspp_control_def steer_def(void)
{
    nspp_control_def d = nspp_control_def_default();
    d.tick_gain = 0.25f;
    d.alpha_drive_rad = 0.35f;
    return d;
}

/* alpha_drive_rad 0, or the defaults under paper_strict: the previous mode changes
 * nothing (no steering, one switch at 0.03). */
static void check_prev_changes_nothing(const nspp_control_def *dp)
{
    const nspp_control_def d = *dp;
    for (int i = 0; i < 64; i++) {
        const float a = -3.1f + 0.1f * (float)i;
        const nspp_vec t = V(80.0f * cosf(a), 80.0f * sinf(a));
        nspp_wheels w0, w1;
        const nspp_control_mode m0 = nspp_control_wheel_speeds(&d, V(0, 0), 0.0f, t, SPEED, TICK, &w0);
        const nspp_control_mode m1 = nspp_control_steer(&d, NSPP_CONTROL_FORWARD, V(0, 0), 0.0f, t, SPEED, TICK, &w1);
        assert_int_equal(m0, m1);
        assert_float_equal(w0.vl, w1.vl, 0.0f);
        assert_float_equal(w0.vr, w1.vr, 0.0f);
    }
}

static void test_control_steer_default_is_the_paper_law(void **state)
{
    (void)state;
    nspp_control_def d = nspp_control_def_default();
    d.alpha_drive_rad = 0.0f;
    check_prev_changes_nothing(&d);
    d = nspp_control_def_default();
    d.paper_strict = true;
    check_prev_changes_nothing(&d);
}

/* alpha_drive_rad 0.5, gain 1 (docs/paper.md#steer-while-driving): a driving robot
 * keeps driving at 0.05 and 0.3 rad (turning the whole 0.05 this tick, gain 1; at 0.3 the
 * wheel sum caps the turn), a robot that was stopped turns in place, and past 0.5 rad a
 * driving one turns in place too. */
static void test_control_steers_up_to_half_a_radian(void **state)
{
    (void)state;
    nspp_control_def d = nspp_control_def_default();
    d.alpha_drive_rad = 0.5f;
    nspp_wheels w;
    const float s = 0.05f, a = 0.3f, b = 0.55f;
    const nspp_vec q = V(300.0f * cosf(s), 300.0f * sinf(s));
    const nspp_vec t = V(300.0f * cosf(a), 300.0f * sinf(a)), u = V(300.0f * cosf(b), 300.0f * sinf(b));
    assert_int_equal(nspp_control_steer(&d, NSPP_CONTROL_FORWARD, V(0, 0), 0.0f, q, SPEED, TICK, &w),
                     NSPP_CONTROL_FORWARD);
    assert_float_equal((w.vr - w.vl) / (2.0f * d.half_axle_px) * TICK, s, 1e-4f);
    assert_true(w.vr + w.vl > 0.0f);
    assert_int_equal(nspp_control_steer(&d, NSPP_CONTROL_FORWARD, V(0, 0), 0.0f, t, SPEED, TICK, &w),
                     NSPP_CONTROL_FORWARD);
    const float turn = (w.vr - w.vl) / (2.0f * d.half_axle_px) * TICK;
    assert_true(turn > 0.0f && turn <= a + 1e-4f);
    assert_true(w.vr + w.vl > 0.0f && fabsf(w.vr) + fabsf(w.vl) <= 2.0f * SPEED + 1e-3f);
    assert_int_equal(nspp_control_steer(&d, NSPP_CONTROL_STOP, V(0, 0), 0.0f, q, SPEED, TICK, &w),
                     NSPP_CONTROL_ROTATE);
    assert_int_equal(nspp_control_steer(&d, NSPP_CONTROL_STOP, V(0, 0), 0.0f, t, SPEED, TICK, &w),
                     NSPP_CONTROL_ROTATE);
    assert_int_equal(nspp_control_steer(&d, NSPP_CONTROL_FORWARD, V(0, 0), 0.0f, u, SPEED, TICK, &w),
                     NSPP_CONTROL_ROTATE);
}

/* Hysteresis: at 0.2 rad a driving robot keeps driving and turns tick_gain x alpha this
 * tick, within |vr| + |vl| <= 2 speed; a rotating one keeps rotating; past alpha_drive
 * both turn in place. */
static void test_control_steer_turns_while_driving_with_hysteresis(void **state)
{
    (void)state;
    const nspp_control_def d = steer_def();
    for (int sgn = -1; sgn <= 1; sgn += 2) {
        const float a = 0.2f * (float)sgn;
        const nspp_vec t = V(300.0f * cosf(a), 300.0f * sinf(a));
        nspp_wheels w;
        assert_int_equal(nspp_control_steer(&d, NSPP_CONTROL_FORWARD, V(0, 0), 0.0f, t, SPEED, TICK, &w),
                         NSPP_CONTROL_FORWARD);
        assert_true(w.vl > 0.0f && w.vr > 0.0f);
        assert_true(fabsf(w.vl) + fabsf(w.vr) <= 2.0f * SPEED + 1e-3f);
        const float turn = (w.vr - w.vl) / (2.0f * d.half_axle_px) * TICK;
        assert_float_equal(turn, d.tick_gain * a, 1e-4f);
        assert_int_equal(nspp_control_steer(&d, NSPP_CONTROL_ROTATE, V(0, 0), 0.0f, t, SPEED, TICK, &w),
                         NSPP_CONTROL_ROTATE);
        assert_float_equal(w.vl, -w.vr, 1e-4f);
        const float b = 0.4f * (float)sgn;
        const nspp_vec u = V(300.0f * cosf(b), 300.0f * sinf(b));
        assert_int_equal(nspp_control_steer(&d, NSPP_CONTROL_FORWARD, V(0, 0), 0.0f, u, SPEED, TICK, &w),
                         NSPP_CONTROL_ROTATE);
    }
}

/* One robot on the integrator: the law sees its pose `delay` ticks old, the wheels turn
 * at gl and gr times the command. Returns the first tick from which the true centre
 * stays within tol of the target to the end (n ticks), or -1. */
static int drive_faulty(const nspp_control_def *d, float h0, int delay, float gl, float gr, float tol, int n)
{
    enum { MAXD = 4 };
    const nspp_vec target = V(400, 250);
    nspp_vec p = V(100, 100), hp[MAXD];
    float h = h0, hh[MAXD];
    for (int k = 0; k < MAXD; k++) {
        hp[k] = p;
        hh[k] = h;
    }
    nspp_control_mode mode = NSPP_CONTROL_STOP;
    int in_since = -1;
    for (int k = 0; k < n; k++) {
        /* hp[k % MAXD] holds the pose of tick k; the law reads tick k - delay. */
        hp[k % MAXD] = p;
        hh[k % MAXD] = h;
        const int old = (k - delay + MAXD) % MAXD;
        const nspp_vec mp = k >= delay ? hp[old] : hp[0];
        const float mh = k >= delay ? hh[old] : hh[0];
        nspp_wheels w;
        mode = nspp_control_steer(d, mode, mp, mh, target, SPEED, TICK, &w);
        w.vl *= gl;
        w.vr *= gr;
        nspp_control_integrate(&p, &h, w, d->half_axle_px, TICK);
        const bool in = hypotf(p.x - target.x, p.y - target.y) < tol;
        if (in && in_since < 0)
            in_since = k;
        if (!in)
            in_since = -1;
    }
    return in_since;
}

/* Issue #20: from 16 headings, with the pose 1, 2 or 3 ticks late and each wheel's gain
 * in [0.9, 1.1], the steering law reaches the point (2 px, the agent's arrival tolerance)
 * and stays there: no limit cycle. */
static void test_control_steer_converges_late_pose_and_wheel_gains(void **state)
{
    (void)state;
    const nspp_control_def d = steer_def();
    const float gains[3] = {0.9f, 1.0f, 1.1f};
    const float dist = hypotf(300.0f, 150.0f);
    int worst = 0;
    for (int delay = 1; delay <= 3; delay++)
        for (int gi = 0; gi < 3; gi++)
            for (int gj = 0; gj < 3; gj++)
                for (int i = 0; i < 16; i++) {
                    const float h0 = nspp_control_wrap_angle((float)i * NSPP_PI / 8.0f);
                    const int t = drive_faulty(&d, h0, delay, gains[gi], gains[gj], 2.0f, 1500);
                    assert_true(t >= 0);
                    if (t > worst)
                        worst = t;
                }
    /* In about the time of the straight drive at the slowest wheel, plus the turn. */
    assert_true(worst < (int)(dist / (0.9f * SPEED * TICK)) + 60);
    /* The no-overshoot law (gain 1) with a 1-tick-late pose does not settle: the reason
     * for tick_gain < 1 (docs/faults.md#own-pose). */
    const nspp_control_def plain = nspp_control_def_default();
    int plain_ok = 0;
    for (int i = 0; i < 16; i++)
        if (drive_faulty(&plain, nspp_control_wrap_angle((float)i * NSPP_PI / 8.0f), 1, 1.0f, 1.0f, 1.0f, 1500) >= 0)
            plain_ok++;
    assert_true(plain_ok < 16);
    printf("  control: steering law within 2 px from 16 headings x delay 1-3 x wheel gains 0.9-1.1 (worst %d ticks); "
           "no-overshoot law, 1 tick late: %d of 16\n",
           worst, plain_ok);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_control_defaults_are_the_papers),
        cmocka_unit_test(test_control_wrap_angle_half_open),
        cmocka_unit_test(test_control_polar_sign_convention),
        cmocka_unit_test(test_control_rotation_mode_turns_in_place_towards_alpha),
        cmocka_unit_test(test_control_forward_mode_speed_is_the_robot_speed),
        cmocka_unit_test(test_control_strict_normalisation_halves_the_speed),
        cmocka_unit_test(test_control_threshold_switch_at_003),
        cmocka_unit_test(test_control_stop_at_target),
        cmocka_unit_test(test_control_rotation_never_overshoots),
        cmocka_unit_test(test_control_strict_rotation_flips),
        cmocka_unit_test(test_control_forward_never_passes_the_point),
        cmocka_unit_test(test_control_integrate_unicycle),
        cmocka_unit_test(test_control_regress_nearly_straight_tick_moves),
        cmocka_unit_test(test_control_arrives_from_every_heading),
        cmocka_unit_test(test_control_steer_default_is_the_paper_law),
        cmocka_unit_test(test_control_steers_up_to_half_a_radian),
        cmocka_unit_test(test_control_steer_turns_while_driving_with_hysteresis),
        cmocka_unit_test(test_control_steer_converges_late_pose_and_wheel_gains),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
