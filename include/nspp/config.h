/// @file config.h
/// Compile-time capacities of libnspp. Every value is an `#ifndef` default: override
/// it with `-DNAME=value` or put the overrides in a header named by
/// `-DNSPP_USER_CONFIG='"my_config.h"'`. Each comment gives the RAM it costs at the
/// default value; `bench/` and `make firmware` print the real figures.
#ifndef NSPP_CONFIG_H
#define NSPP_CONFIG_H

#ifdef NSPP_USER_CONFIG
#include NSPP_USER_CONFIG
#endif

/// Voronoi sites per diagram (obstacle corners, extra corners, disk corners, own
/// centre) and the planner's store of static sites. Vertices and edges are sized from it
/// by Euler's bound (see voronoi.h). The host default holds a 8 000 x 8 000 px
/// warehouse (14 844 static sites, docs/scale.md) in one diagram. Costs about 239 bytes
/// per site in `nspp_voronoi` with 16-bit indices (N <= 5000), about 340 with 32-bit ones
/// (5.6 MB at 16 384), 126 with the firmware switches (NSPP_VORONOI_WIDE 0,
/// NSPP_VORONOI_CELLS 0; see NSPP_VORONOI_BYTES); plus 8 bytes per site in the planner
/// and the graph's nodes and links (graph.h, 32-bit ids from about 10 900 sites on).
#ifndef NSPP_MAX_SITES
#define NSPP_MAX_SITES 16384
#endif

/// Sites of one windowed plan's diagram (nspp_planner_def.window_px > 0, docs/scale.md):
/// the static sites inside the window, its disk sites and the own centre. 0 compiles the
/// window out (the firmware image: its floors fit one diagram). 8 bytes per site in
/// `nspp_planner` (128 KiB at the host default).
#ifndef NSPP_MAX_WINDOW_SITES
#define NSPP_MAX_WINDOW_SITES NSPP_MAX_SITES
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

/// Grid wide walk: 1 keeps the int64 segment walk for grids wider or taller than
/// NSPP_GRID_SPAN_LIMIT (16 384) px; 0 compiles it out (firmware flash) and
/// nspp_grid_init returns NSPP_ERR_RANGE for such a grid (every planner map spans
/// 880 px). Costs nothing in RAM.
#ifndef NSPP_GRID_WIDE
#define NSPP_GRID_WIDE 1
#endif

/// Robots in one fleet. Costs sizeof(nspp_robot) (680 bytes with NSPP_MAX_PATH = 64)
/// per robot in `nspp_fleet`.
#ifndef NSPP_MAX_ROBOTS
#define NSPP_MAX_ROBOTS 32
#endif

/// Static obstacle polygons in a map (the map's arrays stay owned by the caller). The
/// host default holds a 10 000 x 10 000 px warehouse of 200 x 60 px racks (about 1 600).
/// Costs 16 bytes per polygon in the testbed's map (a pointer and a count).
#ifndef NSPP_MAX_OBSTACLES
#define NSPP_MAX_OBSTACLES 2048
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
#endif

/// Cells of the occupancy grid (width * height). One bit per cell per layer:
/// NSPP_GRID_LAYERS * NSPP_GRID_MAX_CELLS / 8 bytes = 1.5 MiB at the default 6 291 456
/// cells (24 x 2^18) and 2 layers (a 10 000 x 10 000 px floor at 4 px cells needs
/// 2 500 x 2 500 = 6 250 000; an 880 x 880 px map 220 x 220 = 48 400, the firmware's 48 416).
#ifndef NSPP_GRID_MAX_CELLS
#define NSPP_GRID_MAX_CELLS 6291456
#endif

/// Distinct robot radii in one fleet: the fleet keeps one planner (static grid layer
/// dilated for that radius) per radius. Costs sizeof(nspp_planner) each in `nspp_fleet`
/// (dominated by the grid and Voronoi workspaces, see planner.h).
#ifndef NSPP_MAX_RADII
#define NSPP_MAX_RADII 2
#endif

/// Attach links of the start or of the target to visible navigation points (each). The
/// graph reserves 2 * NSPP_MAX_ATTACH links (8 bytes each with 16-bit ids).
#ifndef NSPP_MAX_ATTACH
#define NSPP_MAX_ATTACH 64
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

NSPP_STATIC_ASSERT(NSPP_MAX_SITES >= 3, "a Voronoi diagram needs room for 3 sites");
NSPP_STATIC_ASSERT(NSPP_MAX_ROBOTS >= 1, "a fleet needs at least one robot");
NSPP_STATIC_ASSERT(NSPP_MAX_RADII >= 1, "a fleet needs a planner for at least one radius");
NSPP_STATIC_ASSERT(NSPP_MAX_PATH >= 2, "a path holds at least start and target");
NSPP_STATIC_ASSERT(NSPP_GRID_MAX_CELLS % 32 == 0, "grid capacity is a whole number of 32-bit words");

#endif /* NSPP_CONFIG_H */
