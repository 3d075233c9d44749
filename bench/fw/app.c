/* The shipped firmware image, the one `make firmware` measures against the flash budget:
 * startup + libnspp + the scenario in flash + a one-line result. It does what an AGV
 * controller does (no profiler, no instruction counter, no stack painting: those live in
 * the bench image, main.c):
 *   1. nspp_planner_init and one replan of robot 8 of fig12b with the 7 higher robots
 *      as disks (the detour around obstacle 6 is expected);
 *   2. nspp_fleet_init and FW_TICKS ticks of nspp_fleet_step + nspp_fleet_integrate.
 * Prints "nspp-fw: OK" (or "nspp-fw: FAILED <step>") and exits with 0 (or 1). The
 * planner and the fleet share one static union, as in main.c. */
#include <nspp/fleet.h>

#include "fw_io.h"
#include "scenario.h"

#define FW_TICKS 6
#define FW_DT 0.038f

static union {
    nspp_planner planner;
    nspp_fleet fleet;
} ws;
static nspp_path path;
static nspp_robot_def robot_defs[FW_ROBOTS];
static nspp_wheels wheels[FW_ROBOTS];

static int fail(const char *what)
{
    fw_puts("nspp-fw: FAILED ");
    fw_puts(what);
    fw_putc('\n');
    return 1;
}

int main(void)
{
    nspp_planner_def pdef = nspp_planner_def_default();
    pdef.radius_px = 20.0f;
    pdef.cell_px = NSPP_FW_CELL_PX;
    if (nspp_planner_init(&ws.planner, &pdef, &fig12b) != NSPP_OK)
        return fail("planner_init");
    const nspp_view view = {view_disks, FW_ROBOTS - 1, NULL};
    if (nspp_planner_plan(&ws.planner, &view, starts[7], goals[7], &path) != NSPP_OK || path.n < 3)
        return fail("replan");

    nspp_fleet_def def = fw_scenario_fleet_def(robot_defs, NSPP_FW_CELL_PX);
    if (nspp_fleet_init(&ws.fleet, &def) != NSPP_OK)
        return fail("fleet_init");
    for (int t = 0; t < FW_TICKS; t++) {
        if (nspp_fleet_step(&ws.fleet, FW_DT, wheels) != NSPP_OK)
            return fail("fleet_step");
        nspp_fleet_integrate(&ws.fleet, wheels, FW_DT);
    }
    fw_puts("nspp-fw: OK\n");
    return 0;
}
