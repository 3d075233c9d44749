/* Cortex-M4F port of the core control-law and sector-avoidance tests (paper §3.3-3.4):
 * angle wrap, polar coordinates, the mode switch, wheel-speed bounds, a closed loop that
 * settles (docs/paper.md#no-overshoot), and Eq. 6's sector with the forward corridor
 * (docs/paper.md#side-corridor). */
#include <math.h>

#include <nspp/avoid.h>
#include <nspp/control.h>

#include "fw_test.h"

static nspp_vec V(float x, float y)
{
    nspp_vec v = {x, y};
    return v;
}

static void test_control_wrap_angle(void)
{
    FW_CHECK_NEAR(nspp_control_wrap_angle(0.0f), 0.0f, 1e-6f);
    FW_CHECK_NEAR(nspp_control_wrap_angle(1.5f * NSPP_PI), -0.5f * NSPP_PI, 1e-5f);
    FW_CHECK_NEAR(nspp_control_wrap_angle(-1.5f * NSPP_PI), 0.5f * NSPP_PI, 1e-5f);
    FW_CHECK_NEAR(nspp_control_wrap_angle(5.0f * NSPP_PI + 0.25f), -NSPP_PI + 0.25f, 1e-4f);
    const float w = nspp_control_wrap_angle(-NSPP_PI);
    FW_CHECK(w > -NSPP_PI && w <= NSPP_PI); /* (-pi, pi] */
}

static void test_control_polar(void)
{
    nspp_polar p = nspp_control_polar(V(0, 0), 0.0f, V(10, 0));
    FW_CHECK_NEAR(p.rho, 10.0f, 1e-5f);
    FW_CHECK_NEAR(p.alpha, 0.0f, 1e-6f);
    p = nspp_control_polar(V(5, 5), 0.0f, V(5, 15));
    FW_CHECK_NEAR(p.rho, 10.0f, 1e-5f);
    FW_CHECK_NEAR(p.alpha, 0.5f * NSPP_PI, 1e-5f);
    p = nspp_control_polar(V(0, 0), 0.5f * NSPP_PI, V(3, 4));
    FW_CHECK_NEAR(p.rho, 5.0f, 1e-5f);
    FW_CHECK_NEAR(p.alpha, atan2f(4.0f, 3.0f) - 0.5f * NSPP_PI, 1e-5f);
}

static void test_control_modes_and_bounds(void)
{
    const nspp_control_def d = nspp_control_def_default();
    nspp_wheels w;
    /* Straight ahead: forward mode, both wheels forward, within 2k. */
    FW_CHECK_EQ(nspp_control_wheel_speeds(&d, V(0, 0), 0.0f, V(100, 0), 100.0f, 0.038f, &w), NSPP_CONTROL_FORWARD);
    FW_CHECK(w.vl >= 0.0f && w.vr >= 0.0f);
    FW_CHECK(fabsf(w.vl) + fabsf(w.vr) <= 200.0f + 1e-3f);
    FW_CHECK(0.5f * (w.vl + w.vr) > 0.0f);
    /* Target to the left: rotate in place, counter-clockwise (vr > vl). */
    FW_CHECK_EQ(nspp_control_wheel_speeds(&d, V(0, 0), 0.0f, V(0, 100), 100.0f, 0.038f, &w), NSPP_CONTROL_ROTATE);
    FW_CHECK_NEAR(w.vr, -w.vl, 1e-4f);
    FW_CHECK(w.vr > 0.0f);
    FW_CHECK(fabsf(w.vl) + fabsf(w.vr) <= 200.0f + 1e-3f);
    /* On the point: stop. */
    FW_CHECK_EQ(nspp_control_wheel_speeds(&d, V(7, 7), 1.0f, V(7, 7), 100.0f, 0.038f, &w), NSPP_CONTROL_STOP);
    FW_CHECK_NEAR(w.vl, 0.0f, 1e-6f);
    FW_CHECK_NEAR(w.vr, 0.0f, 1e-6f);
}

static void test_control_closed_loop_settles(void)
{
    /* Target behind and to the side: rotate, then drive; the rotation must not flip back
     * and forth forever (the literal discrete law does: docs/paper.md#no-overshoot). */
    const nspp_control_def d = nspp_control_def_default();
    nspp_vec pos = V(100, 100);
    float heading = 0.0f;
    const nspp_vec target = V(40, 180);
    int switches = 0, forward_ticks = 0;
    nspp_control_mode last = NSPP_CONTROL_ROTATE;
    int t;
    for (t = 0; t < 400; t++) {
        nspp_wheels w;
        nspp_control_mode m = nspp_control_wheel_speeds(&d, pos, heading, target, 100.0f, 0.038f, &w);
        if (m == NSPP_CONTROL_STOP)
            break;
        if (m != last)
            switches++;
        last = m;
        forward_ticks += m == NSPP_CONTROL_FORWARD;
        nspp_control_integrate(&pos, &heading, w, d.half_axle_px, 0.038f);
        if (sqrtf((pos.x - target.x) * (pos.x - target.x) + (pos.y - target.y) * (pos.y - target.y)) < 1.0f)
            break;
    }
    FW_CHECK(t < 400);
    FW_CHECK(switches <= 6);
    /* 100 px at 100 px/s is ~26 ticks of driving. */
    FW_CHECK(forward_ticks >= 20 && forward_ticks <= 60);
}

static void test_control_integrate_unicycle(void)
{
    nspp_vec pos = V(0, 0);
    float heading = 0.0f;
    nspp_wheels straight = {50.0f, 50.0f};
    nspp_control_integrate(&pos, &heading, straight, 20.0f, 2.0f);
    FW_CHECK_NEAR(pos.x, 100.0f, 1e-3f);
    FW_CHECK_NEAR(pos.y, 0.0f, 1e-4f);
    /* Turn in place: w = (vr - vl) / 2l = 40 / 40 = 1 rad/s for pi/2 s. */
    nspp_wheels spin = {-20.0f, 20.0f};
    nspp_control_integrate(&pos, &heading, spin, 20.0f, 0.5f * NSPP_PI);
    FW_CHECK_NEAR(heading, 0.5f * NSPP_PI, 1e-4f);
    FW_CHECK_NEAR(pos.x, 100.0f, 1e-3f);
    /* A quarter circle of radius 20 (v = 20, w = 1): exact arc integration. */
    nspp_vec p2 = V(0, 0);
    float h2 = 0.0f;
    nspp_wheels arc = {0.0f, 40.0f};
    nspp_control_integrate(&p2, &h2, arc, 20.0f, 0.5f * NSPP_PI);
    FW_CHECK_NEAR(p2.x, 20.0f, 1e-3f);
    FW_CHECK_NEAR(p2.y, 20.0f, 1e-3f);
}

static nspp_avoid_agent A(float x, float y, float heading, int prio)
{
    nspp_avoid_agent a = {{x, y}, heading, 20.0f, prio};
    return a;
}

static void test_avoid_sector_and_corridor(void)
{
    const nspp_avoid_def d = nspp_avoid_def_default();
    FW_CHECK_STATUS(nspp_avoid_def_validate(&d), NSPP_OK);
    const nspp_avoid_agent self = A(0, 0, 0.0f, 1);
    nspp_avoid_agent o;
    o = A(50, 0, 0.0f, 2);  /* straight ahead, well inside R = 4.5 * 20 = 90 */
    FW_CHECK_EQ(nspp_avoid_classify(&d, &self, &o), NSPP_AVOID_SECTOR);
    o = A(60, 30, 0.0f, 2); /* 26.6 deg off, 67 px */
    FW_CHECK_EQ(nspp_avoid_classify(&d, &self, &o), NSPP_AVOID_SECTOR);
    o = A(95, 0, 0.0f, 2);  /* beyond R */
    FW_CHECK(nspp_avoid_classify(&d, &self, &o) != NSPP_AVOID_SECTOR);
    o = A(-50, 0, 0.0f, 2); /* behind */
    FW_CHECK_EQ(nspp_avoid_classify(&d, &self, &o), NSPP_AVOID_NONE);
    o = A(0, 70, 0.0f, 2);  /* abeam, 90 deg: neither sector nor corridor (lateral 70) */
    FW_CHECK_EQ(nspp_avoid_classify(&d, &self, &o), NSPP_AVOID_NONE);
    o = A(25, 35, 0.0f, 2); /* 54 deg off but only 35 px to the side, 25 ahead: corridor */
    FW_CHECK_EQ(nspp_avoid_classify(&d, &self, &o), NSPP_AVOID_CORRIDOR);
    nspp_avoid_def strict = d;
    strict.paper_strict = true;
    FW_CHECK_EQ(nspp_avoid_classify(&strict, &self, &o), NSPP_AVOID_NONE);
}

static void test_avoid_priorities(void)
{
    const nspp_avoid_def d = nspp_avoid_def_default();
    const nspp_avoid_agent self = A(0, 0, 0.0f, 2);
    nspp_avoid_agent others[3] = {A(60, 0, 0.0f, 1), A(0, 0, 0.0f, 2), A(300, 0, 0.0f, 3)};
    int cause = 7;
    nspp_avoid_reason why = NSPP_AVOID_SECTOR;
    /* A higher-priority robot ahead and itself are ignored; the lower one is far. */
    FW_CHECK(!nspp_avoid_must_stop(&d, &self, others, 3, &cause, &why));
    FW_CHECK_EQ(cause, -1);
    others[2] = A(70, 10, 0.0f, 3);
    FW_CHECK(nspp_avoid_must_stop(&d, &self, others, 3, &cause, &why));
    FW_CHECK_EQ(cause, 2);
    FW_CHECK_EQ(why, NSPP_AVOID_SECTOR);
    nspp_avoid_def bad = d;
    bad.sector_h = -1.0f;
    FW_CHECK(nspp_avoid_def_validate(&bad) != NSPP_OK);
}

int main(void)
{
    static const fw_test tests[] = {
        FW_TEST(test_control_wrap_angle),
        FW_TEST(test_control_polar),
        FW_TEST(test_control_modes_and_bounds),
        FW_TEST(test_control_closed_loop_settles),
        FW_TEST(test_control_integrate_unicycle),
        FW_TEST(test_avoid_sector_and_corridor),
        FW_TEST(test_avoid_priorities),
    };
    return fw_run("control", tests, FW_COUNT(tests));
}
