/* The warehouse-floor image (docs/firmware.md#a-real-floor): one agent of the real-floor
 * image's configuration on a generated warehouse floor whose static layer lives in flash
 * (nspp_fw_floor_config.h). It loads the roadmap and the floor from their const arrays
 * (in place: nothing is copied to RAM), initialises the agent's windowed planner on them,
 * plans robot 1's leg across the floor (west wall aisle to east wall aisle) and prints
 * the path ("path" lines, compared by `make firmware` with the host's plan of the same
 * leg on the same blobs, firmware/floor_host.c), replans it (the cost-to-go to the goal
 * is then cached: what a tick pays), then runs agent ticks along it. Painted
 * stack and (under -icount) instructions per call as the bench image prints them. Exit
 * status 0 when every call returned what is expected. */
#include <nspp/agent.h>
#include <nspp/geom.h>

#include "floor_common.h"
#include "fw_io.h"
#include "fw_measure.h"

static nspp_agent agent;
static nspp_roadmap rm;
static nspp_floor fl;
static int failed(const char *what, nspp_status st)
{
    fw_puts("nspp-fw-floor: FAILED ");
    fw_puts(what);
    fw_puts(": ");
    fw_put_i((int32_t)st);
    fw_putc('\n');
    const nspp_capacity_info *c = nspp_planner_capacity(&agent.planner);
    if (c->limit != NSPP_LIMIT_NONE) {
        fw_puts("  ");
        put_capacity(c);
        fw_putc('\n');
    }
    fw_flush();
    return 1;
}

int main(void)
{
    uint32_t loop = 0;
    fw_icount_start();
    icount_ok = fw_cmdline_has("icount") && fw_icount_calibrate(&loop);
    nspp_status st = NSPP_OK;
    FW_MEASURE("nspp_roadmap_load", st = nspp_roadmap_load(&rm, fwfloor, fwfloor_LEN));
    if (st != NSPP_OK)
        return failed("nspp_roadmap_load", st);
    FW_MEASURE("nspp_floor_load", st = nspp_floor_load(&fl, fwfloor_floor, fwfloor_floor_LEN));
    if (st != NSPP_OK)
        return failed("nspp_floor_load", st);
    const nspp_point start = fwfloor_start[FW_FLOOR_LEG], goal = fwfloor_goal[FW_FLOOR_LEG];
    nspp_agent_def def = nspp_agent_def_default();
    def.robot.priority = 1;
    def.robot.radius_px = 20.0f;
    def.robot.start = nspp_vec_of(start);
    def.robot.goal = nspp_vec_of(goal);
    def.robot.heading_rad = 0.0f;
    def.robot.speed_px_s = 100.0f;
    def.robot.round_trips = 0;
    def.planner = fw_floor_planner_def();
    def.planner.roadmap = &rm;
    def.planner.floor = &fl;
    FW_MEASURE("nspp_agent_init", st = nspp_agent_init(&agent, &def, &fwfloor_map));
    if (st != NSPP_OK)
        return failed("nspp_agent_init", st);
    fw_puts("nspp-fw-floor: floor ");
    fw_put_i(fwfloor_map.bounds.x1);
    fw_puts(" x ");
    fw_put_i(fwfloor_map.bounds.y1);
    fw_puts(" px, ");
    fw_put_i(fwfloor_map.n_obstacles);
    fw_puts(" racks; roadmap ");
    fw_put_i(rm.n_nodes);
    fw_puts(" nodes (");
    fw_put_u(fwfloor_LEN);
    fw_puts(" B), floor ");
    fw_put_i(fl.n_sites);
    fw_puts(" static sites, grid ");
    fw_put_i(fl.grid_w);
    fw_puts(" x ");
    fw_put_i(fl.grid_h);
    fw_puts(" (");
    fw_put_u(fwfloor_floor_LEN);
    fw_puts(" B), in flash\n");

    /* The leg across the floor, no robot in view: the plan the host makes too. */
    static nspp_path path;
    const nspp_view view = {NULL, 0, NULL};
    /* The first plan to a goal also computes its cost-to-go over the roadmap (once per
     * leg goal); the replan after it is what every tick pays, and must give the same path. */
    FW_MEASURE("planner.first_plan", st = nspp_planner_plan(&agent.planner, &view, start, goal, &path));
    if (st != NSPP_OK)
        return failed("nspp_planner_plan", st);
    const int first_n = path.n;
    const uint32_t first_hash = fw_floor_path_hash(&path);
    FW_MEASURE("nspp_planner_plan", st = nspp_planner_plan(&agent.planner, &view, start, goal, &path));
    if (st != NSPP_OK || path.n != first_n || fw_floor_path_hash(&path) != first_hash) {
        fw_puts("nspp-fw-floor: FAILED the replan differs from the first plan\n");
        fw_flush();
        return 1;
    }
    const nspp_planner_stats *s = nspp_planner_stats_get(&agent.planner);
    fw_puts("path status 0 spliced ");
    fw_put_i(s->spliced);
    fw_puts(" windowed ");
    fw_put_i(s->windowed);
    fw_puts(" sites ");
    fw_put_i(s->n_sites);
    fw_puts(" exits ");
    fw_put_i(s->n_exits);
    fw_puts(" points ");
    fw_put_i(path.n);
    fw_putc('\n');
    for (int i = 0; i < path.n; i++) {
        fw_puts("path-pt ");
        fw_put_i(path.p[i].x);
        fw_putc(' ');
        fw_put_i(path.p[i].y);
        fw_putc('\n');
    }
    fw_puts("path-hash ");
    fw_put_hex(fw_floor_path_hash(&path));
    fw_putc('\n');
    if (!s->spliced) {
        fw_puts("nspp-fw-floor: FAILED the leg across the floor was not spliced\n");
        fw_flush();
        return 1;
    }

    /* The agent drives along it: ticks of replan + law, the integrator as the wheels. */
    nspp_vec pos = agent.pos;
    float heading = agent.heading_rad;
    for (int t = 0; t < 4; t++) {
        const nspp_agent_input in = {(float)t * 0.038f, 0.038f, pos, heading, NULL, 0};
        nspp_wheels w;
        FW_MEASURE("agent.tick", st = nspp_agent_step(&agent, &in, &w));
        if (st != NSPP_OK)
            return failed("nspp_agent_step", st);
        nspp_control_integrate(&pos, &heading, w, agent.half_axle_px, 0.038f);
    }
    if (agent.path.n < 2) {
        fw_puts("nspp-fw-floor: FAILED no path after the ticks\n");
        fw_flush();
        return 1;
    }
    /* The floor's full diagram does not fit a window's RAM: the paper's plan (window_px
     * 0) must be NSPP_ERR_CAPACITY naming the sites it needed, not a crash. */
    agent.planner.def.window_px = 0.0f;
    st = nspp_planner_plan(&agent.planner, &view, start, goal, &path);
    const nspp_capacity_info *c = nspp_planner_capacity(&agent.planner);
    fw_puts("full diagram: ");
    fw_puts(nspp_status_str(st));
    fw_puts(" (");
    put_capacity(c);
    fw_puts(")\n");
    const bool named = st == NSPP_ERR_CAPACITY && c->limit == NSPP_LIMIT_SITES && c->needed > fl.n_sites &&
                       path.n == 0;
    fw_puts(named ? "nspp-fw-floor: OK\n" : "nspp-fw-floor: FAILED the full diagram's capacity error\n");
    fw_flush();
    return named ? 0 : 1;
}
