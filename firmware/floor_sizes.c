/* Workspace sizes of the warehouse-floor image (nspp_fw_floor_config.h), read with
 * `arm-none-eabi-nm -S` by firmware/fw_floor_report.sh: each array is sizeof(<type>). */
#include <nspp/agent.h>
#include <nspp/planner.h>
#include <nspp/roadmap.h>

#define FW_SIZE(type) char fwsize__##type[sizeof(type)];

FW_SIZE(nspp_agent)
FW_SIZE(nspp_planner)
FW_SIZE(nspp_voronoi)
FW_SIZE(nspp_graph)
FW_SIZE(nspp_grid)
FW_SIZE(nspp_roadmap_goal)
