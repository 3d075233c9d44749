/* The warehouse-floor firmware image (build/fwimg/nspp_fw_floor.elf, docs/firmware.md#a-real-floor):
 * the real-floor image's agent (nspp_fw_real_config.h: every real-floor switch on) with
 * windowed plans spliced into a static roadmap, on a floor far larger than its RAM. The
 * floor is compiled on the host into two read-only blobs the image links as const arrays
 * in flash (testbed --compile-map FLOOR.json -o roadmap.h --floor floor.h --c-array NAME):
 * the roadmap (nspp_roadmap_load) and the compiled floor, the static grid and sites
 * (nspp_floor_load; the grid reads its words in place, nspp_grid_view). RAM then holds one
 * window, not the floor:
 *   NSPP_MAX_SITES, NSPP_MAX_WINDOW_SITES 224: the sites of one window's diagram (a
 *     300 px window on the generated warehouses: at most 199 with 7 disks in view), so the
 *     Voronoi (126 B per site), graph (about 90 B per site) and site lists (16 B per site)
 *     are the paper image's; a plan that needs the floor's whole diagram (the fallback
 *     when no window holds a route) is NSPP_ERR_CAPACITY, NSPP_LIMIT_SITES, with the count;
 *   NSPP_GRID_MAX_CELLS 32: the grid's own layer is one word (the static layer is the
 *     floor blob's, in flash);
 *   NSPP_ROADMAP_MAX_NODES / _LINKS: the compiled roadmap's own counts (fwfloor_caps.h,
 *     generated from the blob by firmware/floor.mk), since the cost-to-go to a leg goal
 *     (nspp_roadmap_goal, 6 B per node) is the one array that still follows the floor;
 *   NSPP_ROADMAP_BUILD 0: no roadmap store (the roadmap is the flash blob's);
 *   NSPP_ROADMAP_BUCKETS 16: the bucket index the blobs were compiled with (the host's
 *     compile build sets the same); 514 B of the planner's RAM;
 *   NSPP_MAX_OBSTACLES: the floor's racks (fwfloor_caps.h; no RAM: the map is in flash);
 *   NSPP_MAX_PATH 64: a spliced path follows the roadmap's jumps to the goal;
 *   NSPP_CAPACITY_INFO 1: capacity errors name their limit and count (a 1 MiB part has
 *     the flash).
 * NSPP_VORONOI_WIDE stays 0: a window's sites span at most 3 x 300 px < 1 024 px. */
#ifndef NSPP_FW_FLOOR_CONFIG_H
#define NSPP_FW_FLOOR_CONFIG_H

#include "nspp_fw_real_config.h"
#include "fwfloor_caps.h" /* FW_FLOOR_NODES, FW_FLOOR_LINKS, FW_FLOOR_OBSTACLES (generated) */

/* Parked robots giving way (docs/agent.md#parked-robots) deepen the worst stack by 64 B
 * (the no-route tick's second plan), more than the 72 B of RAM this image has spare. */
#undef NSPP_AGENT_PARK_ASIDE
#define NSPP_AGENT_PARK_ASIDE 0

/* The full-diagram retry (docs/paper.md#full-diagram-retry) keeps a wait in the agent, its
 * tunable in the def and a switch in the planner: off here, the image's RAM left as it was. */
#undef NSPP_AGENT_FULL_RETRY
#define NSPP_AGENT_FULL_RETRY 0

/* The stuck rule (docs/paper.md#stuck-leg-window) keeps a switch in the planner: off here
 * too, for the same reason. */
#undef NSPP_AGENT_STUCK_WINDOW
#define NSPP_AGENT_STUCK_WINDOW 0

#undef NSPP_MAX_SITES
#define NSPP_MAX_SITES 224
#undef NSPP_MAX_WINDOW_SITES
#define NSPP_MAX_WINDOW_SITES 224
#undef NSPP_GRID_MAX_CELLS
#define NSPP_GRID_MAX_CELLS 32
#undef NSPP_MAX_OBSTACLES
#define NSPP_MAX_OBSTACLES FW_FLOOR_OBSTACLES
#undef NSPP_MAX_PATH
#define NSPP_MAX_PATH 64
#undef NSPP_CAPACITY_INFO
#define NSPP_CAPACITY_INFO 1
#define NSPP_ROADMAP_MAX_NODES FW_FLOOR_NODES
#define NSPP_ROADMAP_MAX_LINKS FW_FLOOR_LINKS
#define NSPP_ROADMAP_BUILD 0
#define NSPP_ROADMAP_BUCKETS 16

/* The window the image plans with (px). */
#define NSPP_FW_FLOOR_WINDOW_PX 300.0f

#endif
