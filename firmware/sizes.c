/* Workspace sizes at the configuration this file is compiled with, readable without
 * running anything: each array below is exactly sizeof(<type>) bytes, and
 * `arm-none-eabi-nm -S` prints its size (firmware/fw_report.sh reads them). Compiled twice:
 * with config.h's defaults and with nspp_fw_config.h. Entries appear as modules land. */
#include <nspp/types.h>

#define FW_SIZE(type) char fwsize__##type[sizeof(type)];
#define FW_CONST(name, value) char fwsize__##name[(value)];

FW_CONST(NSPP_MAX_SITES, NSPP_MAX_SITES)
FW_CONST(NSPP_MAX_ROBOTS, NSPP_MAX_ROBOTS)
FW_CONST(NSPP_GRID_MAX_CELLS, NSPP_GRID_MAX_CELLS)
FW_CONST(NSPP_MAX_PATH, NSPP_MAX_PATH)

#include <nspp/grid.h>
FW_SIZE(nspp_grid)
#include <nspp/planner.h>
FW_SIZE(nspp_path)
#include <nspp/voronoi.h>
FW_SIZE(nspp_voronoi)
#include <nspp/graph.h>
FW_SIZE(nspp_planner)
#include <nspp/agent.h>
FW_SIZE(nspp_agent)
FW_SIZE(nspp_peer_table)
#include <nspp/fleet.h>
FW_SIZE(nspp_fleet)
FW_SIZE(nspp_robot)
