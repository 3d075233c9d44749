/* Capacities of the firmware image (bench/fw/main.c), sized for the paper's maps instead
 * of config.h's host defaults. Used with -DNSPP_USER_CONFIG='"nspp_fw_config.h"'.
 *
 * The paper's maps: 880 x 880 px rectangular world, robot radius 20 px, at most 9 static
 * obstacles of at most 8 corners (Fig. 12b has 9; Fig. 12c's concave one has 8), up to 8
 * robots (Fig. 12, circle benchmark) and a few moving obstacles.
 *
 * Sites in one robot's view (DESIGN step 3), worst paper map (fig12b-like, 8 robots):
 *   boundary extra corners every 2 diameters = 80 px: 4 * 880 / 80 = 44
 *   obstacle corners, dilated (<= 8 each)     9 * 8   = 72
 *   obstacle edge extra corners every 40 px: perimeter <= 9 * 480 / 40 = 108
 *   7 higher-priority robot disks + 2 movers, 8 corners each        = 72
 *   own centre                                                        = 1
 *   total ~ 300, so 320 sites with some slack.
 * Grid: 880 / 8 px cells = 110 x 110 = 12 100 cells -> 12 288 (1.5 KiB per layer).
 *   (4 px cells need 48 400 cells = 12 KiB for the two layers: too much for 64 KiB next
 *   to the Voronoi workspace; 8 px cells stay well inside the 20 px robot radius.)
 * Path: 32 points is plenty for a shortcut path (paths in the paper have < 10 corners). */
#ifndef NSPP_FW_CONFIG_H
#define NSPP_FW_CONFIG_H

#define NSPP_MAX_SITES 320
#define NSPP_MAX_ROBOTS 8
#define NSPP_MAX_OBSTACLES 12
#define NSPP_MAX_POLY_VERTICES 16
#define NSPP_MAX_MOVERS 2
#define NSPP_MAX_MOVER_POINTS 8
#define NSPP_GRID_MAX_CELLS 12288
#define NSPP_MAX_PATH 32

/* The cell edge the image uses with this grid capacity (px). */
#define NSPP_FW_CELL_PX 8

#endif
