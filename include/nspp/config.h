/// @file config.h
/// Compile-time capacities of libnspp. Every value is an `#ifndef` default: override
/// it with `-DNAME=value` or put the overrides in a header named by
/// `-DNSPP_USER_CONFIG='"my_config.h"'`. Each comment gives the RAM it costs at the
/// default value; `bench/` and `make firmware` print the real figures.
#ifndef NSPP_CONFIG_H
#define NSPP_CONFIG_H

#include <stdint.h>

#ifdef NSPP_USER_CONFIG
#include NSPP_USER_CONFIG
#endif

/// Voronoi sites per diagram (obstacle corners, extra corners, disk corners, own
/// centre) and the planner's store of static sites. Vertices and edges are sized from it
/// by Euler's bound (see voronoi.h). Costs about 239 bytes per site in `nspp_voronoi` with
/// 16-bit indices (N <= 5000), about 340 with 32-bit ones, 126 with the firmware switches
/// (NSPP_VORONOI_WIDE 0, NSPP_VORONOI_CELLS 0; see NSPP_VORONOI_BYTES); plus 8 bytes per
/// site in the planner and the graph's nodes and links (graph.h, 32-bit ids from about
/// 10 900 sites on). Every agent owns a planner, so this is paid once per robot: a
/// warehouse floor is built with larger values (docs/scale.md: 16 384 holds an
/// 8 000 x 8 000 px floor's 14 844 static sites in one diagram).
#ifndef NSPP_MAX_SITES
#define NSPP_MAX_SITES 512
#endif

/// Sites of one windowed plan's diagram (nspp_planner_def.window_px > 0, docs/scale.md):
/// the static sites inside the window, its disk sites and the own centre; at most
/// NSPP_MAX_SITES. 0 compiles the window out (the firmware image: its floors fit one
/// diagram). 8 bytes per site in `nspp_planner`. Left at its derived default
/// (NSPP_MAX_SITES) the configuration symbol reads "wsitesauto".
#ifndef NSPP_MAX_WINDOW_SITES
#define NSPP_MAX_WINDOW_SITES NSPP_MAX_SITES
#define NSPP_MAX_WINDOW_SITES_TAG_ auto
#else
#define NSPP_MAX_WINDOW_SITES_TAG_ NSPP_MAX_WINDOW_SITES
#endif

/// Navigation points of one static roadmap. Default: every vertex of a full diagram of
/// the static sites (2 per site + 4) when windowed plans are compiled in
/// (NSPP_MAX_WINDOW_SITES > 0), else 0 (no roadmap: the firmware image). 10 bytes per
/// node with 16-bit graph ids (point 8, CSR offset 2), 12 with 32-bit ones; the
/// cost-to-go adds 6 / 8 bytes per node (nspp_roadmap_goal, roadmap.h).
#ifndef NSPP_ROADMAP_MAX_NODES
#if NSPP_MAX_WINDOW_SITES > 0
#define NSPP_ROADMAP_MAX_NODES (2 * NSPP_MAX_SITES + 4)
#else
#define NSPP_ROADMAP_MAX_NODES 0
#endif
#endif
/// Links of one static roadmap. Default: every edge of a full diagram of the static
/// sites (3 per site + 4). 4 bytes per link with 16-bit ids (both CSR directions), 8
/// with 32-bit ones.
#ifndef NSPP_ROADMAP_MAX_LINKS
#define NSPP_ROADMAP_MAX_LINKS (NSPP_ROADMAP_MAX_NODES > 0 ? 3 * NSPP_MAX_SITES + 4 : 0)
#endif
/// Exits of one spliced plan: the roadmap nodes inside the window whose route leaves it,
/// lowest cost-to-go first, that the planner links into the window's graph (a choice of
/// the method, not a capacity: more candidates only add segment tests). 6 bytes each.
#ifndef NSPP_ROADMAP_EXITS
#define NSPP_ROADMAP_EXITS 48
#endif
/// 1 (default): a windowed planner builds its static roadmap at init into its own
/// nspp_roadmap_store (roadmap.h) unless given a compiled one (nspp_planner_def.roadmap).
/// 0: no store in `nspp_planner` (its bytes of RAM saved, docs/scale.md#the-compiled-roadmap);
/// a windowed planner must be given a roadmap loaded from a blob (nspp_roadmap_load).
#ifndef NSPP_ROADMAP_BUILD
#define NSPP_ROADMAP_BUILD 1
#endif
/// Buckets per side of the roadmap's spatial index (a window finds its nodes and static
/// sites in its buckets, not among all): 2 * (NSPP_ROADMAP_BUCKETS^2 + 1) graph ids in
/// `nspp_planner` (roadmap nodes, static sites). Default 64 from 4 096 sites on (32 KiB
/// with 32-bit ids; 125 px buckets on an 8 000 px floor), else 16 (1 KiB with 16-bit ids).
#ifndef NSPP_ROADMAP_BUCKETS
#if NSPP_MAX_SITES >= 4096
#define NSPP_ROADMAP_BUCKETS 64
#else
#define NSPP_ROADMAP_BUCKETS 16
#endif
#endif

/// Live-lock detection in the agent (livelock.h, docs/paper.md#waiting-chains): 1 makes
/// repeated yields without progress lengthen the yields that follow; 0 compiles it out
/// (the 32 KiB firmware image: about 184 bytes of flash) and every yield lasts yield_s.
/// No RAM either way (the state stays in `nspp_agent`), and no struct changes, so it is
/// not part of the configuration symbol.
#ifndef NSPP_AGENT_LIVELOCK
#define NSPP_AGENT_LIVELOCK 1
#endif

/// Views bounded by relevance (docs/scale.md#views-bounded-by-relevance): 1 keeps out of
/// a windowed agent's view (nspp_planner_def.window_px > 0) the movers and peers whose
/// disks cannot reach its plan's window, so a plan's work follows the robots near it, not
/// the fleet; a planner without a window (the paper's, the default) still sees every one.
/// 0 compiles it out (the firmware images, which have no window). No RAM, no struct
/// change: not part of the configuration symbol.
#ifndef NSPP_AGENT_RELEVANT_VIEW
#define NSPP_AGENT_RELEVANT_VIEW 1
#endif

/// Parked robots give way (docs/paper.md#parked-give-way, docs/agent.md#parked-robots): 1
/// (default) makes an arrived robot that a waiting peer names as its blocker (a route
/// that only its disk closes, or a higher robot's sector) step aside to the nearest free
/// spot where it cuts no passage, and return to its goal once the way is clear; and a
/// robot without a route names the parked peer that closes it. 0 compiles it out (the
/// 32 KiB firmware image: it does not fit its flash) and an arrived robot never moves.
/// Its few bytes of state are in `nspp_agent` either way: no layout change, not part of
/// the configuration symbol.
#ifndef NSPP_AGENT_PARK_ASIDE
#define NSPP_AGENT_PARK_ASIDE 1
#endif

/// Route yield (docs/paper.md#route-yield, docs/agent.md#route-yield): 1 (default) makes a
/// robot without a route that a higher robot, stopped by its sector or its guard, names
/// as what it waits for back off first (a yield of yield_s, after stall_s without
/// progress), and that higher robot hold its own stall yield while the lower one backs
/// off; a guard stop names the peer whose disk stopped it. 0 compiles it out (the 32 KiB
/// firmware image: flash). No state, no layout change, not part of the configuration symbol.
#ifndef NSPP_AGENT_ROUTE_YIELD
#define NSPP_AGENT_ROUTE_YIELD 1
#endif

/// Full-diagram retry (docs/paper.md#full-diagram-retry): 1 (default) makes a windowed
/// agent (nspp_planner_def.window_px > 0) whose plan fell back to the full diagram and
/// found no route there plan only in its window (the splice, the leg's window) for
/// nspp_agent_def.full_retry_s before it tries the full diagram again, so a robot boxed
/// in pays the full diagram once per interval, not every tick. 0 compiles it out: every
/// windowed plan without a route in its window falls back to the full diagram. Only with
/// a window (NSPP_MAX_WINDOW_SITES > 0): nothing in the paper and real-floor firmware
/// images; 0 in the warehouse-floor image (its RAM kept as it was).
/// Its fields (agent, def, planner) exist only with it: a layout difference that
/// nspp_agent_init's size check reports, not in the configuration symbol.
#ifndef NSPP_AGENT_FULL_RETRY
#define NSPP_AGENT_FULL_RETRY 1
#endif

/// Stuck near the goal (docs/paper.md#stuck-leg-window): 1 (default) makes a windowed agent
/// whose spliced plans (a long leg, docs/scale.md#the-static-roadmap) have brought it no
/// closer to its goal for twice stall_s, with the goal within two windows of it on each
/// axis, plan in the leg's own window (the box of start and goal grown by window_px, with
/// every peer that reaches it in view) instead of the splice until it gets closer: beyond
/// the window a spliced route keeps the static clearance only, so two routes each closed
/// by parked robots just past the window can take turns as the window moves with the
/// robot, and it turns back and forth in place for ever. Only with the roadmap
/// (NSPP_ROADMAP_MAX_NODES > 0): nothing in the paper and real-floor firmware images; 0 in
/// the warehouse-floor image (its RAM kept as it was). Its field (the planner's
/// splice_off) exists only with it: a layout difference that nspp_agent_init's size
/// check reports, not in the configuration symbol.
#ifndef NSPP_AGENT_STUCK_WINDOW
#define NSPP_AGENT_STUCK_WINDOW 1
#endif

/// Static site offset: 1 lets nspp_planner_def.site_offset_px place the static sites
/// that far out from the obstacles instead of on the grid's dilated outline
/// (docs/paper.md#site-offset), with the plan without the own site when the own site
/// leaves no route (docs/paper.md#own-site-retry); 0 compiles both out (the paper
/// firmware image's flash) and the field is ignored (the dilated outline, as at 0).
/// Not part of the configuration symbol (the field exists either way).
#ifndef NSPP_PLANNER_SITE_OFFSET
#define NSPP_PLANNER_SITE_OFFSET 1
#endif

/// Narrow gaps (docs/paper.md#narrow-gaps): 1 lets nspp_gvd_build keep a Voronoi vertex
/// or edge that the grid's half-cell slack rejects when its exact static clearance is at
/// least radius + margin (a gap the grid closes but a robot fits through), and makes
/// nspp_gvd_segment_free test segments near such pieces exactly; only when
/// nspp_gvd_space.narrow_gaps is set (the planner, unless paper_strict). 0 compiles it
/// out: the grid alone decides, as in the paper. No RAM beyond the space's 24 bytes
/// (the fields exist either way); not part of the configuration symbol.
#ifndef NSPP_GVD_NARROW_GAPS
#define NSPP_GVD_NARROW_GAPS 1
#endif

/// Capacity info: 1 makes the planner keep which capacity ran out and how many were
/// needed (nspp_planner_capacity, planner.h); 0 compiles that out (the firmware image's
/// flash: about 200 bytes) and nspp_planner_capacity then always reports NSPP_LIMIT_NONE (the
/// status stays NSPP_ERR_CAPACITY). Costs 12 bytes of RAM per planner either way.
#ifndef NSPP_CAPACITY_INFO
#define NSPP_CAPACITY_INFO 1
#endif

/// Voronoi wide arithmetic: 1 keeps the 128-bit and multiword predicates for sites
/// spanning up to NSPP_VORONOI_SPAN_MAX px; 0 compiles them out (firmware flash) and
/// nspp_voronoi_build returns NSPP_ERR_RANGE when the sites span more than 1023 px in x
/// or in y (every planner map spans 880 px). 1 also keeps each queued event's circle
/// terms for exact ties and each beach-line arc its site's position: 80 bytes per site
/// of `nspp_voronoi`, and its keys are 64-bit.
#ifndef NSPP_VORONOI_WIDE
#define NSPP_VORONOI_WIDE 1
#endif

/// Voronoi cells: 1 builds, for each site, the ordered edge list of its cell
/// (nspp_voronoi_cell) and the border edges and 4 corner vertices that close the cells;
/// 0 leaves all of that out (firmware flash and time: the planner uses the Voronoi edges
/// only, and finds the one cell it needs by scanning them; same plans) and saves
/// `cell_start` (2 bytes per site) of RAM. The Voronoi edges are clipped either way.
#ifndef NSPP_VORONOI_CELLS
#define NSPP_VORONOI_CELLS 1
#endif

/// Grid layers: 2 builds the static and the dynamic layer; 1 the static one only (the
/// planner tests its disks exactly and never draws in the dynamic layer): saves
/// NSPP_GRID_MAX_CELLS / 8 bytes of RAM per grid and one load per cell test of the
/// segment walk. Drawing in NSPP_LAYER_DYNAMIC then returns NSPP_ERR_CAPACITY (grid.h).
#ifndef NSPP_GRID_LAYERS
#define NSPP_GRID_LAYERS 2
#endif
#if NSPP_GRID_LAYERS != 1 && NSPP_GRID_LAYERS != 2
#error "NSPP_GRID_LAYERS is 1 or 2"
#endif

/// Agent fault model (docs/faults.md): peers predicted from their message's age and
/// grown, lost peers, the own pose moved on over its latency and smoothed, the mode
/// switch's hysteresis, the safety guard, the planner margin grown by the pose error.
/// 1 (default) builds it (about 1.8 KiB of Cortex-M4 flash); 0 keeps the ideal-bus agent
/// (the def's error fields are unused). No RAM difference. Part of the configuration
/// symbol: a caller's headers and the library must agree on it.
#ifndef NSPP_AGENT_FAULT_MODEL
#define NSPP_AGENT_FAULT_MODEL 1
#endif

/// Error bound of the blended pose estimate (docs/faults.md#estimate-bound): 1 (default)
/// makes nspp_agent_def.pose_est_factor default to 0.5, so peer disks, the guard and the
/// static margin are sized by the error of the estimate the agent steers by and broadcasts;
/// 0 makes it 1 (pose_error_px, the bound of one measurement). Only with
/// NSPP_AGENT_FAULT_MODEL. No code, RAM or layout difference.
#ifndef NSPP_AGENT_EST_BOUND
#define NSPP_AGENT_EST_BOUND 1
#endif

/// Mover lanes (docs/faults.md#mover-lanes): with a stated pose error, a robot inside a
/// mover's lane (its sweep over 4 x mover_lookahead_s) keeps to a contact guard instead of
/// waiting on its sector there, and one outside does not step in unless going straight on
/// at its speed keeps the mover clear over that horizon. 1 (default) builds it; 0 leaves
/// the lanes to the mover escape alone (flash). Only with NSPP_AGENT_FAULT_MODEL. No RAM
/// or layout difference, not in the configuration symbol.
#ifndef NSPP_AGENT_MOVER_LANE
#define NSPP_AGENT_MOVER_LANE 1
#endif

/// Mover escape in any direction (docs/faults.md#mover-escape): a robot a mover would
/// reach drives out along the best of 16 directions round it (turning in place first when
/// needed, the turn's time counted) instead of straight ahead or back only. 1 (default)
/// builds it; 0 keeps ahead or back. Only with NSPP_AGENT_FAULT_MODEL and a stated pose
/// error (fault-free runs keep ahead or back). No RAM or layout difference, not in the
/// configuration symbol.
#ifndef NSPP_AGENT_MOVER_TURN
#define NSPP_AGENT_MOVER_TURN 1
#endif

/// Route hysteresis under pose error (docs/paper.md#noise-hysteresis): 1 (default) widens
/// an agent's planner.hysteresis_px by 0.75 x pose_error_px (1.5 x the blended estimate's
/// bound) when a pose error is stated and no mover is in view, so the previous route is
/// kept while it is free and no longer than the new one by more than the noise can change
/// their lengths; 0 keeps hysteresis_px as given. Only with NSPP_AGENT_FAULT_MODEL; nothing
/// changes without a stated pose error or under paper_strict. No RAM or layout difference.
#ifndef NSPP_AGENT_NOISE_HYSTERESIS
#define NSPP_AGENT_NOISE_HYSTERESIS 1
#endif

/// Time in state (nspp_agent.state_s): 1 (default) adds each tick's dt to the bucket of
/// what the robot did (a few instructions per tick); 0 leaves the buckets at 0 (flash).
/// The buckets are in the struct either way: no layout change, not in the symbol.
#ifndef NSPP_AGENT_TIME_IN_STATE
#define NSPP_AGENT_TIME_IN_STATE 1
#endif

/// Speed scaling and moving priority (docs/paper.md#speed-scaling, #moving-priority): 1
/// (default) lets a robot slow down against its peers' predicted motion instead of only
/// stop/go, and builds nspp_avoid_def.priority_mode = NSPP_PRIORITY_MOVING; 0 keeps the
/// sector's stop/go and path priority only (flash). No RAM or layout difference.
#ifndef NSPP_AGENT_SPEED_SCALING
#define NSPP_AGENT_SPEED_SCALING 1
#endif

/// Default priority mode of nspp_avoid_def_default (NSPP_PRIORITY_PATH or _MOVING), chosen
/// from the circle sweeps (docs/paper.md#moving-priority). Without NSPP_AGENT_SPEED_SCALING
/// it is path priority.
#ifndef NSPP_AVOID_DEFAULT_MODE
#define NSPP_AVOID_DEFAULT_MODE NSPP_PRIORITY_MOVING
#endif

/// Predicted peer motion over a short horizon (docs/paper.md#yield-guard-motion,
/// #peer-lookahead): 1 (default) makes a yielding robot's contact guard keep clear of where
/// its lower peers will be after the tick, and its back-off of where every peer and mover
/// will be, and builds nspp_agent_def.peer_lookahead_s (plan
/// around a higher peer's disk moved on along its broadcast motion, with a two-tick contact
/// constraint); 0 keeps the guard against the peers' present disks and ignores the field
/// (flash). No RAM or layout difference.
#ifndef NSPP_AGENT_HORIZON
#define NSPP_AGENT_HORIZON 1
#endif

/// The safety guard against a peer's motion in the coming tick (docs/agent.md#guard-peer-motion):
/// 1 (default) makes the guard (NSPP_AGENT_FAULT_MODEL) keep guard_gap_px also to where a
/// peer's fresh message's broadcast motion takes it this tick, as well as to where it is;
/// 0 keeps the present disk only (flash; nothing without the fault model). No RAM or
/// layout difference.
#ifndef NSPP_AGENT_GUARD_MOTION
#define NSPP_AGENT_GUARD_MOTION 1
#endif

/// Following a higher peer (docs/paper.md#follow-higher): 1 (default) builds
/// nspp_agent_def.follow_deg (a higher peer that drives away ahead on about this robot's
/// heading is kept out of by speed instead of planned around); 0 ignores the field (flash).
/// No RAM or layout difference.
#ifndef NSPP_AGENT_FOLLOW
#define NSPP_AGENT_FOLLOW 1
#endif

/// Steering while driving (control.h: tick_gain, alpha_drive_rad, nspp_control_steer's
/// hysteresis): 1 (default) builds it; 0 leaves the paper's forward law and the
/// no-overshoot limit only (the firmware image's flash) and the two fields are ignored.
/// No RAM difference.
#ifndef NSPP_CONTROL_STEER
#define NSPP_CONTROL_STEER 1
#endif

/// Grid views: 1 lets a grid read its static layer in place from caller memory
/// (nspp_grid_view, grid.h: a compiled floor in flash, docs/scale.md#the-compiled-floor),
/// so a windowed planner's RAM holds no floor-sized grid; costs one pointer per grid and
/// a test per grid query. Default: on where the static roadmap is compiled in
/// (NSPP_ROADMAP_MAX_NODES > 0), off elsewhere (the paper and real-floor firmware
/// images, whose floors fit RAM: no flash or instruction spent on it).
#ifndef NSPP_GRID_EXTERNAL
#define NSPP_GRID_EXTERNAL (NSPP_ROADMAP_MAX_NODES > 0)
#endif

/// Grid wide walk: 1 keeps the int64 segment walk for grids wider or taller than
/// NSPP_GRID_SPAN_LIMIT (16 384) px; 0 compiles it out (firmware flash) and
/// nspp_grid_init returns NSPP_ERR_RANGE for such a grid (every planner map spans
/// 880 px). Costs nothing in RAM.
#ifndef NSPP_GRID_WIDE
#define NSPP_GRID_WIDE 1
#endif

/// Robots in one fleet, and peers in one agent's peer table (agent.h). Costs
/// sizeof(nspp_agent) + sizeof(nspp_robot) per robot in `nspp_fleet` (each agent owns its
/// planner) and about 56 bytes per peer in every `nspp_agent`. Sets of robots are bitsets
/// of NSPP_ROBOT_SET_WORDS 32-bit words (no fixed 64-robot ceiling); at most 65 535
/// (a priority is 16 bits on the wire, msg.h).
#ifndef NSPP_MAX_ROBOTS
#define NSPP_MAX_ROBOTS 32
#endif

/// Static obstacle polygons in a map (the map's arrays stay owned by the caller).
/// Costs 8 bytes per polygon where a planner keeps bounding boxes (a warehouse floor of
/// 200 x 60 px racks needs more: 1 705 at 10 000 x 10 000 px, docs/scale.md).
#ifndef NSPP_MAX_OBSTACLES
#define NSPP_MAX_OBSTACLES 64
#endif

/// Vertices of one obstacle polygon. Costs nothing permanent (stack-free loops).
#ifndef NSPP_MAX_POLY_VERTICES
#define NSPP_MAX_POLY_VERTICES 64
#endif

/// Scripted moving obstacles in a fleet. Costs about 32 bytes each.
#ifndef NSPP_MAX_MOVERS
#define NSPP_MAX_MOVERS 8
#endif

/// Points of one moving obstacle's scripted polyline. Pointer to caller memory.
#ifndef NSPP_MAX_MOVER_POINTS
#define NSPP_MAX_MOVER_POINTS 32
#endif

/// Disks (moving obstacles + higher-priority robots) in one robot's view.
/// Costs 12 bytes each in a view.
#ifndef NSPP_MAX_DISKS
#define NSPP_MAX_DISKS (NSPP_MAX_ROBOTS + NSPP_MAX_MOVERS)
#define NSPP_MAX_DISKS_TAG_ auto /* derived: the configuration symbol says "disksauto" */
#else
#define NSPP_MAX_DISKS_TAG_ NSPP_MAX_DISKS
#endif

/// Cells of the occupancy grid (width * height). One bit per cell per layer:
/// NSPP_GRID_LAYERS * NSPP_GRID_MAX_CELLS / 8 bytes = 16 KiB at the default 65 536 cells
/// and 2 layers (256 x 256 cells; an 880 x 880 px map at 4 px cells needs 220 x 220 = 48 400;
/// a 10 000 x 10 000 px floor 2 500 x 2 500 = 6 250 000, docs/scale.md).
#ifndef NSPP_GRID_MAX_CELLS
#define NSPP_GRID_MAX_CELLS 65536
#endif

/// Attach links of the start or of the target to visible navigation points (each). The
/// graph reserves 2 * NSPP_MAX_ATTACH links (8 bytes each with 16-bit ids, 16 with 32-bit
/// ones). Sized by the disks a view can hold: a start in a crowd sees the navigation
/// points between its neighbours' disks, 220 in circle-128's centre (docs/scale.md#128-robots),
/// so 2 per robot, at least 64: 64 up to 32 robots (the defaults, the firmware images),
/// 128 up to 64, 256 up to 128 (6 KiB more per planner than 64 at 32-bit ids), 512 beyond.
/// A plan that needs more is NSPP_ERR_CAPACITY (NSPP_LIMIT_ATTACH) and its robot stands.
#ifndef NSPP_MAX_ATTACH
#if NSPP_MAX_ROBOTS <= 32
#define NSPP_MAX_ATTACH 64
#elif NSPP_MAX_ROBOTS <= 64
#define NSPP_MAX_ATTACH 128
#elif NSPP_MAX_ROBOTS <= 128
#define NSPP_MAX_ATTACH 256
#else
#define NSPP_MAX_ATTACH 512
#endif
#endif

/// Points of a planned path (start, shortcut waypoints, target). 8 bytes each.
#ifndef NSPP_MAX_PATH
#define NSPP_MAX_PATH 64
#endif

/// Compile-time check usable from C11 and C++ (public headers are included by C++ code).
#ifdef __cplusplus
#define NSPP_STATIC_ASSERT(c, msg) static_assert(c, msg)
#else
#define NSPP_STATIC_ASSERT(c, msg) _Static_assert(c, msg)
#endif

/// Configuration symbol: one identifier that spells out every capacity and switch above,
/// e.g. nspp_config_sites512_vwide1_vcells1_glayers2_gwide1_faults1_cells65536_robots32_obstacles64
/// _polyv64_movers8_moverpts32_disksauto_path64_wsitesauto_attach64_capinfo1 at the defaults. The library
/// defines it (weak, in a section that is never loaded: no flash, no RAM); every checked
/// entry point's macro (NSPP_CONFIG_SIZEOF, types.h) makes the caller's code refer to the
/// name its own configuration gives. A caller compiled with other values than the library
/// therefore fails to link with "undefined reference to `nspp_config_sites256_...'",
/// which says which values it used; `nm libnspp.a | grep nspp_config_` shows the
/// library's. docs/integrating.md#what-happens-on-a-mismatch.
/// The values are pasted into the name, so each must be one decimal literal (256, not
/// (256), 0x100 or 256u); NSPP_MAX_DISKS and NSPP_MAX_WINDOW_SITES left at their derived
/// defaults read "disksauto" and "wsitesauto".
/// A new capacity or switch that changes a public struct or a behaviour is added here
/// (and to tools/nspp_install.sh, which reads the name back to bake the installed config.h).
#define NSPP_CONFIG_NAME_(sites, vwide, vcells, glayers, gwide, faults, cells, robots, obstacles, polyv, movers,   \
                          moverpts, disks, path, wsites, attach, capinfo)                                         \
    nspp_config_sites##sites##_vwide##vwide##_vcells##vcells##_glayers##glayers##_gwide##gwide##_faults##faults##_cells##cells##_robots##robots##_obstacles##obstacles##_polyv##polyv##_movers##movers##_moverpts##moverpts##_disks##disks##_path##path##_wsites##wsites##_attach##attach##_capinfo##capinfo
#define NSPP_CONFIG_NAME(...) NSPP_CONFIG_NAME_(__VA_ARGS__)
#define NSPP_CONFIG_SYMBOL                                                                                         \
    NSPP_CONFIG_NAME(NSPP_MAX_SITES, NSPP_VORONOI_WIDE, NSPP_VORONOI_CELLS, NSPP_GRID_LAYERS, NSPP_GRID_WIDE,     \
                     NSPP_AGENT_FAULT_MODEL, NSPP_GRID_MAX_CELLS, NSPP_MAX_ROBOTS, NSPP_MAX_OBSTACLES,           \
                     NSPP_MAX_POLY_VERTICES, NSPP_MAX_MOVERS, NSPP_MAX_MOVER_POINTS, NSPP_MAX_DISKS_TAG_,       \
                     NSPP_MAX_PATH, NSPP_MAX_WINDOW_SITES_TAG_, NSPP_MAX_ATTACH,            \
                     NSPP_CAPACITY_INFO)

NSPP_STATIC_ASSERT(NSPP_MAX_SITES >= 3, "a Voronoi diagram needs room for 3 sites");
NSPP_STATIC_ASSERT(NSPP_MAX_ROBOTS >= 1, "a fleet needs at least one robot");
NSPP_STATIC_ASSERT(NSPP_MAX_ROBOTS <= 65535, "peer slots and priorities are 16-bit");
NSPP_STATIC_ASSERT(NSPP_MAX_WINDOW_SITES >= 0 && NSPP_MAX_WINDOW_SITES <= NSPP_MAX_SITES,
                   "a windowed diagram is one Voronoi diagram: 0 ... NSPP_MAX_SITES sites");
NSPP_STATIC_ASSERT(NSPP_MAX_PATH >= 2, "a path holds at least start and target");
NSPP_STATIC_ASSERT(NSPP_GRID_MAX_CELLS % 32 == 0, "grid capacity is a whole number of 32-bit words");

/// A set of robots (peer-table slots or fleet indices 0 .. NSPP_MAX_ROBOTS-1) as a
/// bitset. Clear it with nspp_robot_set_clear (or zero the struct).
#define NSPP_ROBOT_SET_WORDS ((NSPP_MAX_ROBOTS + 31) / 32)
typedef struct nspp_robot_set {
    uint32_t w[NSPP_ROBOT_SET_WORDS]; ///< bit (k % 32) of w[k / 32] is member k
} nspp_robot_set;

/// Empty the set. O(NSPP_ROBOT_SET_WORDS).
static inline void nspp_robot_set_clear(nspp_robot_set *s)
{
    for (int k = 0; k < NSPP_ROBOT_SET_WORDS; k++)
        s->w[k] = 0;
}

/// Add member k (0 <= k < NSPP_MAX_ROBOTS; others are ignored). O(1).
static inline void nspp_robot_set_add(nspp_robot_set *s, int k)
{
    if (k >= 0 && k < NSPP_MAX_ROBOTS)
        s->w[k / 32] |= (uint32_t)1 << (k % 32);
}

/// True when k is a member (false for k out of range). O(1).
static inline int nspp_robot_set_has(const nspp_robot_set *s, int k)
{
    return k >= 0 && k < NSPP_MAX_ROBOTS && ((s->w[k / 32] >> (k % 32)) & 1u) != 0;
}

#endif /* NSPP_CONFIG_H */
