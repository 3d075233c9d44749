/* The firmware scenario, kept in flash: the map of the paper's Fig. 12b and eight robots
 * of radius 20 (shared by the shipped image app.c and the bench image main.c). The image
 * is robot 8's controller: one agent, the seven others heard as encoded messages. */
#ifndef FW_SCENARIO_H
#define FW_SCENARIO_H

#include <nspp/geom.h>
#include <nspp/planner.h>
#include <nspp/agent.h>
#include <nspp/msg.h>

/* The nine obstacles of Fig. 12b (three interlaced rows), generated at build time from
 * maps/fig12b.json by tools/gen_maps.c. */
#include "maps/fig12b.h"

static const nspp_map fig12b = {{0, 0, PM_FIG12B_W, PM_FIG12B_H}, NSPP_WORLD_RECT, pm_fig12b, PM_FIG12B_N_OBSTACLES};

#define FW_ROBOTS 8
/* Starts evenly along the top, goals straight below (paper Fig. 12). */
static const nspp_point starts[FW_ROBOTS] = {{98, 60}, {196, 60}, {293, 60}, {391, 60},
                                             {489, 60}, {587, 60}, {684, 60}, {782, 60}};
static const nspp_point goals[FW_ROBOTS] = {{98, 820}, {196, 820}, {293, 820}, {391, 820},
                                            {489, 820}, {587, 820}, {684, 820}, {782, 820}};
/* Robot 8's view: robots 1-7 part-way down their columns, in the free bands between the
 * obstacle rows. Robot 8's own column is blocked by obstacle 6 (710..820 x 400..470). */
static const nspp_disk view_disks[FW_ROBOTS - 1] = {
    {{98.0f, 150.0f}, 20.0f}, {{196.0f, 345.0f}, 20.0f}, {{293.0f, 525.0f}, 20.0f}, {{391.0f, 720.0f}, 20.0f},
    {{489.0f, 345.0f}, 20.0f}, {{587.0f, 525.0f}, 20.0f}, {{684.0f, 150.0f}, 20.0f},
};

/* Robot i of the scenario (priority i + 1, radius 20, 100 px/s) from starts[i] to
 * goals[i], facing +y (towards the goals), as an agent. */
static inline nspp_agent_def fw_scenario_agent_def(int i, int32_t cell_px)
{
    nspp_agent_def d = nspp_agent_def_default();
    d.robot.priority = i + 1;
    d.robot.radius_px = 20.0f;
    d.robot.start = nspp_vec_of(starts[i]);
    d.robot.goal = nspp_vec_of(goals[i]);
    d.robot.heading_rad = 0.5f * NSPP_PI;
    d.robot.speed_px_s = 100.0f;
    d.robot.round_trips = 0;
    d.planner.cell_px = cell_px;
    return d;
}

/* What robot 8 hears from robot i < 7 at time t: at its view_disks position, driving
 * down its column at full speed. */
static inline nspp_peer_msg fw_scenario_peer(int i, float t)
{
    nspp_peer_msg m;
    m.priority = i + 1;
    m.stamp_s = t;
    m.pos = view_disks[i].c;
    m.heading_rad = 0.5f * NSPP_PI;
    m.v_px_s = 100.0f;
    m.w_rad_s = 0.0f;
    m.radius_px = view_disks[i].r;
    m.state = NSPP_ROBOT_DRIVING;
    m.yielding = false;
    m.waits_for = 0;
    m.legs_done = 0;
    m.yield_left_s = 0.0f;
    return m;
}

#endif
