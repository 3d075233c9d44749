/* Capacities of the firmware image (firmware/main.c), sized for the paper's maps instead
 * of config.h's host defaults. Used with -DNSPP_USER_CONFIG='"nspp_fw_config.h"'.
 * `make firmware` prints sizeof of every workspace at both configurations.
 *
 * The paper's maps: 880 x 880 px rectangular world, robot radius 20 px, at most 9 static
 * obstacles of at most 8 corners (Fig. 12b has 9 rectangles; Fig. 12c's concave one has
 * 8 corners), up to 8 robots (Fig. 12, circle benchmark), a few moving obstacles.
 *
 * Sites in one robot's view (pipeline step 3), fig12b with 8 robots, robot 8's view:
 *   boundary extra corners every 2 diameters = 80 px: 4 * 836 / 80        ~  44
 *   obstacle corners + extra corners every 40 px on the edges (110 x 70):
 *     9 * (4 + 2 * 2 + 2 * 1)                                            =  90
 *   7 higher-priority robot disks, 8 sites each                          =  56
 *   own centre                                                           =   1
 *   total ~ 190 (the image prints the real count): 256 leaves a third spare.
 * Grid: 880 / 4 px cells = 220 x 220 = 48 400 cells -> 48 416 (a multiple of 32):
 *   6 KiB per layer, the default cell size kept.
 * One agent per image: NSPP_MAX_ROBOTS 8 is its peer table (8 entries of about 56 bytes).
 * Path: 32 points is plenty for a shortcut path (the paper's paths have < 10 corners).
 * Voronoi: NSPP_VORONOI_WIDE 0 compiles out the wide-integer predicates; the sites of an
 * 880 px map span <= 880 px (< 1024), and a wider site set gets NSPP_ERR_RANGE (checked
 * by the test_voronoi_fwcfg test image). NSPP_VORONOI_CELLS 0 leaves out the per-site
 * cell lists: the planner marks the vertices of one cell (its start's) by scanning the
 * edges instead, the same vertex set (test_planner checks both ways give one plan).
 * Grid: NSPP_GRID_WIDE 0 compiles out the int64 segment walk; an 880 px map spans far
 * less than NSPP_GRID_SPAN_LIMIT (16 384 px), and nspp_grid_init returns NSPP_ERR_RANGE
 * for a wider or taller grid (checked by the test_grid_fwcfg test image).
 * NSPP_GRID_LAYERS 1: the planner never draws in the dynamic layer (its disks are tested
 * exactly), so only the static layer is built: 6 KiB of RAM and one load per cell test
 * less; the dynamic layer's calls return NSPP_ERR_CAPACITY (test_grid_fwcfg).
 * Windowed plans (NSPP_MAX_WINDOW_SITES 0) and the named capacity info
 * (NSPP_CAPACITY_INFO 0: nspp_planner_capacity reports NSPP_LIMIT_NONE) are compiled out
 * for flash: an 880 px floor fits one diagram, and the image prints no capacity names. */
#ifndef NSPP_FW_CONFIG_H
#define NSPP_FW_CONFIG_H

#define NSPP_MAX_SITES 224
#define NSPP_MAX_ROBOTS 8
#define NSPP_MAX_OBSTACLES 12
#define NSPP_MAX_POLY_VERTICES 16
#define NSPP_MAX_MOVERS 2
#define NSPP_MAX_MOVER_POINTS 8
#define NSPP_GRID_MAX_CELLS 48416
#define NSPP_MAX_PATH 32
#define NSPP_VORONOI_WIDE 0
#define NSPP_VORONOI_CELLS 0
#define NSPP_GRID_WIDE 0
#define NSPP_GRID_LAYERS 1
#define NSPP_MAX_WINDOW_SITES 0
#define NSPP_CAPACITY_INFO 0
/* The agent's fault model (docs/faults.md) does not fit the 32 KiB image beside the
 * planner: this image is the ideal-bus agent. */
#define NSPP_AGENT_FAULT_MODEL 0
#define NSPP_AGENT_EST_BOUND 0
#define NSPP_AGENT_NOISE_HYSTERESIS 0
#define NSPP_CONTROL_STEER 0
/* The mover lanes (docs/faults.md#mover-lanes) belong to the fault model. */
#define NSPP_AGENT_MOVER_LANE 0
/* So does the guard against a peer's motion in the coming tick (docs/agent.md#guard-peer-motion). */
#define NSPP_AGENT_GUARD_MOTION 0
#define NSPP_AGENT_MOVER_TURN 0

/* Speed scaling with moving priority and the time-in-state counters (docs/paper.md#speed-scaling)
 * do not fit the 32 KiB image either: this image keeps the sector's stop/go with path priority. */
#define NSPP_AGENT_SPEED_SCALING 0
#define NSPP_AGENT_TIME_IN_STATE 0
/* Predicted peer motion (docs/paper.md#yield-guard-motion, #peer-lookahead) does not fit. */
#define NSPP_AGENT_HORIZON 0
/* Following a higher peer (docs/paper.md#follow-higher) needs speed scaling, which is off. */
#define NSPP_AGENT_FOLLOW 0
/* Live-lock detection (longer yields after repeated ones without progress) needs about
 * 184 bytes of flash more than the image has. */
#define NSPP_AGENT_LIVELOCK 0
/* Views bounded by relevance act on windowed plans only, which this image has not. */
#define NSPP_AGENT_RELEVANT_VIEW 0
/* Parked robots giving way (docs/agent.md#parked-robots): about 3.7 KiB of flash it does
 * not have; an arrived robot never moves. */
#define NSPP_AGENT_PARK_ASIDE 0
/* The route yield (docs/paper.md#route-yield) acts on the fault model's grown disks and
 * guard stops, which this image has not; and it has no flash for it. */
#define NSPP_AGENT_ROUTE_YIELD 0
/* The static site offset (docs/paper.md#site-offset) needs about 130 bytes of flash more
 * than the image has: its sites stay on the grid's dilated outline. */
#define NSPP_PLANNER_SITE_OFFSET 0
/* Narrow gaps (docs/paper.md#narrow-gaps) do not fit either: the grid alone decides. */
#define NSPP_GVD_NARROW_GAPS 0

/* The grid cell edge the image plans with (px). */
#define NSPP_FW_CELL_PX 4

#endif
