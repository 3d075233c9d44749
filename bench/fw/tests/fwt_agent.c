/* Cortex-M4F port of core agent tests: two robots, each its own agent, swap sides of a
 * small map around a block, talking only through encoded messages; every tick keeps them
 * apart (centre distance >= 2 radii) and off the block, and both arrive. Plus the init
 * and table statuses. The agents (default capacities) are static. */
#include <math.h>
#include <string.h>

#include <nspp/agent.h>
#include <nspp/geom.h>
#include <nspp/msg.h>

#include "fw_test.h"

static nspp_agent agents[2];

static const nspp_point block[4] = {{180, 110}, {220, 110}, {220, 190}, {180, 190}};
static const nspp_polygon obstacles[1] = {{block, 4}};
static const nspp_map map = {{0, 0, 400, 300}, NSPP_WORLD_RECT, obstacles, 1};

static nspp_agent_def robot(int prio, float sx, float sy, float gx, float gy, float heading)
{
    nspp_agent_def d = nspp_agent_def_default();
    d.robot.priority = prio;
    d.robot.radius_px = 15.0f;
    d.robot.start = (nspp_vec){sx, sy};
    d.robot.goal = (nspp_vec){gx, gy};
    d.robot.heading_rad = heading;
    d.robot.speed_px_s = 100.0f;
    d.robot.round_trips = 0;
    d.robot.half_axle_px = 0.0f;
    return d;
}

/* Each agent's broadcast, as bytes, to the other one. */
static void exchange(float now)
{
    for (int j = 0; j < 2; j++) {
        nspp_peer_msg m;
        uint8_t buf[NSPP_MSG_BYTES];
        nspp_agent_message(&agents[j], &m);
        FW_CHECK_STATUS(nspp_msg_encode(&m, buf, sizeof buf), NSPP_OK);
        FW_CHECK_STATUS(nspp_agent_receive_bytes(&agents[1 - j], buf, sizeof buf, now), NSPP_OK);
    }
}

static void test_agent_two_robots_swap_and_arrive(void)
{
    const nspp_agent_def d0 = robot(1, 60, 150, 340, 150, 0.0f), d1 = robot(2, 340, 160, 60, 140, NSPP_PI);
    FW_CHECK_STATUS(nspp_agent_init(&agents[0], &d0, &map), NSPP_OK);
    FW_CHECK_STATUS(nspp_agent_init(&agents[1], &d1, &map), NSPP_OK);
    int t;
    float closest = 1e9f;
    for (t = 0; t < 600 && !(nspp_agent_done(&agents[0]) && nspp_agent_done(&agents[1])); t++) {
        const float now = (float)t * 0.038f;
        exchange(now);
        nspp_wheels w[2];
        for (int i = 0; i < 2; i++) {
            const nspp_agent_input in = {now, 0.038f, agents[i].pos, agents[i].heading_rad, NULL, 0};
            FW_CHECK_STATUS(nspp_agent_step(&agents[i], &in, &w[i]), NSPP_OK);
        }
        for (int i = 0; i < 2; i++) {
            nspp_vec p = agents[i].pos;
            float h = agents[i].heading_rad;
            nspp_control_integrate(&p, &h, w[i], agents[i].half_axle_px, 0.038f);
            FW_CHECK_STATUS(nspp_agent_set_pose(&agents[i], p, h, now + 0.038f), NSPP_OK);
        }
        const nspp_vec a = agents[0].pos, b = agents[1].pos;
        const float dx = a.x - b.x, dy = a.y - b.y;
        const float dab = sqrtf(dx * dx + dy * dy);
        closest = dab < closest ? dab : closest;
        FW_CHECK(dab >= 30.0f);
        FW_CHECK(nspp_geom_dist_point_polygon(a, block, 4) >= 15.0f - 0.5f);
        FW_CHECK(nspp_geom_dist_point_polygon(b, block, 4) >= 15.0f - 0.5f);
    }
    for (int i = 0; i < 2; i++) {
        FW_CHECK_EQ(agents[i].state, NSPP_ROBOT_ARRIVED);
        FW_CHECK_EQ(agents[i].legs_done, agents[i].legs_total);
    }
    /* 280 px at 100 px/s is at least 74 ticks: no shortcut through the physics. */
    FW_CHECK(t >= 70);
    FW_CHECK(closest >= 30.0f);
}

static void test_agent_init_and_table_statuses(void)
{
    nspp_agent_def d = robot(1, 60, 150, 200, 150, 0.0f); /* goal inside the block */
    FW_CHECK_STATUS(nspp_agent_init(&agents[0], &d, &map), NSPP_ERR_INVALID);
    d.robot.goal = (nspp_vec){340.0f, 150.0f};
    d.robot.priority = 0;
    FW_CHECK_STATUS(nspp_agent_init(&agents[0], &d, &map), NSPP_ERR_INVALID);
    d.robot.priority = NSPP_MAX_ROBOTS + 1;
    FW_CHECK_STATUS(nspp_agent_init(&agents[0], &d, &map), NSPP_OK);
    nspp_peer_msg m;
    memset(&m, 0, sizeof m);
    m.radius_px = 15.0f;
    m.pos = (nspp_vec){300.0f, 250.0f};
    for (int p = 1; p <= NSPP_MAX_ROBOTS; p++) {
        m.priority = p;
        FW_CHECK_STATUS(nspp_agent_receive(&agents[0], &m, 0.0f), NSPP_OK);
    }
    m.priority = NSPP_MAX_ROBOTS + 2;
    FW_CHECK_STATUS(nspp_agent_receive(&agents[0], &m, 0.0f), NSPP_ERR_CAPACITY);
    m.priority = NSPP_MAX_ROBOTS + 1; /* itself */
    FW_CHECK_STATUS(nspp_agent_receive(&agents[0], &m, 0.0f), NSPP_ERR_INVALID);
    const nspp_agent_input bad = {0.0f, 0.0f, agents[0].pos, 0.0f, NULL, 0};
    nspp_wheels w;
    FW_CHECK_STATUS(nspp_agent_step(&agents[0], &bad, &w), NSPP_ERR_INVALID);
}

int main(void)
{
    static const fw_test tests[] = {
        FW_TEST(test_agent_two_robots_swap_and_arrive),
        FW_TEST(test_agent_init_and_table_statuses),
    };
    return fw_run("agent", tests, FW_COUNT(tests));
}
