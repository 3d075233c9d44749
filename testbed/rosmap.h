/* ROS occupancy grids (map_server format: a YAML file naming a PGM or PNG image) as
 * testbed floors: loading with map_server's pixel semantics, conversion of the occupied
 * cells into conservative simple polygons, the scenario hook for
 * "world": {"ros_map": ...}, adaptive extra-corner spacing and the --import-ros tool.
 * Reference: docs/ros-maps.md. Every error is one line naming the file and the field;
 * the functions that read input return 2 for bad input, 0 on success. */
#ifndef TB_ROSMAP_H
#define TB_ROSMAP_H

#include <stddef.h>
#include <stdint.h>

#include "scenario.h"

/* map_server's interpretation modes. */
typedef enum tb_ros_mode { TB_ROS_TRINARY = 0, TB_ROS_SCALE = 1, TB_ROS_RAW = 2 } tb_ros_mode;

/* Cell classes after map_server's thresholds (unknown and scale's in-between values are
 * not free: the conversion treats them as occupied). */
enum { TB_ROS_FREE = 0, TB_ROS_OCCUPIED = 1, TB_ROS_UNKNOWN = 2 };

/* Largest image the loader accepts (cells across and down). */
#define TB_ROS_MAX_SIDE 16384
#define TB_ROS_MAX_CELLS (64L * 1024 * 1024)

typedef struct tb_rosmap {
    char yaml[512];          /* the YAML file as given */
    char image[512];         /* the image path, resolved against the YAML's directory */
    double resolution_m;     /* metres per cell */
    double origin[3];        /* x, y (m) of the lower-left cell's lower-left corner; yaw (rad) = 0 */
    int negate;
    double occupied_thresh, free_thresh;
    tb_ros_mode mode;
    int w, h;                /* cells across and down; row 0 is the top of the image */
    uint8_t *cell;           /* w * h classes (TB_ROS_FREE / OCCUPIED / UNKNOWN), malloc'd */
} tb_rosmap;

/* Parse the YAML text (`file` only names it in messages) into m's metadata (no image).
 * Returns 0 or 2 with "FILE:LINE: FIELD: problem" in err. */
int tb_rosmap_parse_yaml(const char *text, size_t len, const char *file, tb_rosmap *m, char *err,
                         size_t err_len);

/* Read `yaml` and its image; classify every pixel. Returns 0 or 2 (one line in err);
 * on 0, free the cells with tb_rosmap_free. */
int tb_rosmap_load(const char *yaml, tb_rosmap *m, char *err, size_t err_len);
void tb_rosmap_free(tb_rosmap *m);

/* Read a PGM (P5 or P2, maxval 1 ... 65535) or PNG into 8-bit gray (colour channels
 * averaged as map_server does) and alpha (255 when the image has none), malloc'd.
 * Returns 0 or 2 ("FILE: problem" in err). */
int tb_rosmap_read_image(const char *path, int *w, int *h, uint8_t **gray, uint8_t **alpha, char *err,
                         size_t err_len);

/* map_server's rule for one pixel: TB_ROS_FREE, TB_ROS_OCCUPIED or TB_ROS_UNKNOWN. */
int tb_rosmap_classify(const tb_rosmap *m, int gray, int alpha);

/* Windowed plans on imported floors with more static sites than this (unless the
 * scenario sets nspp.window): a window of TB_ROS_WINDOW_DIAMETERS robot diameters. */
#ifndef TB_ROS_WINDOW_SITES
#define TB_ROS_WINDOW_SITES 2048
#endif
#ifndef TB_ROS_WINDOW_DIAMETERS
#define TB_ROS_WINDOW_DIAMETERS 10.0f
#endif
/* Static Voronoi sites the adaptive spacing aims to stay within (tb_rosmap_scenario_finish):
 * only a build whose NSPP_MAX_SITES exceeds it is affected (the warehouse build); there a
 * large floor gets sparser extra corners as long as its GVD stays connected, since every
 * plan's diagram holds every static site (docs/ros-maps.md). */
#ifndef TB_ROS_SITE_BUDGET
#define TB_ROS_SITE_BUDGET 4096
#endif

/* Conversion options. */
typedef struct tb_rosmap_opts {
    double px_per_m;   /* scenario pixels per metre (> 0); default 100 */
    int speck_cells;   /* 8-connected occupied groups of at most this many cells are dropped
                          (reported); default 2; 0 keeps every cell */
    double tol_cells;  /* simplification tolerance, map cells (0 ... 1); default 1 */
    int crop;          /* 1: cut the world to the free cells' bounding box + 1 cell; default 1 */
} tb_rosmap_opts;

tb_rosmap_opts tb_rosmap_opts_default(void);

/* The converted floor, px (y down, x right, (0, 0) the top-left corner of the cropped map). */
typedef struct tb_rosfloor {
    int n;                      /* polygons */
    int cap;
    tb_obstacle_spec *poly;     /* malloc'd */
    int width_px, height_px;    /* world */
    double cell_px;             /* map cell edge in px (resolution * px_per_m) */
    int crop_x0, crop_y0;       /* cells cut away on the left and at the top */
    int crop_w, crop_h;         /* cells kept */
    int specks, speck_cells;    /* groups dropped and their cells */
    int filled;                 /* free cells made occupied (diagonal pinches, 1-cell holes) */
    int cuts;                   /* straight cuts made (holes and vertex limits) */
    int free_cells, occupied_cells;
    uint8_t *occ;               /* crop_w * crop_h: 1 = to be covered (after specks, fills) */
    uint8_t *dropped;           /* crop_w * crop_h: 1 = speck cell, dropped */
} tb_rosfloor;

/* Occupied (and unknown) cells -> simple polygons without holes covering every occupied
 * cell except dropped specks; no point farther than opts->tol_cells from an occupied cell
 * is covered (plus half a px of rounding when cell_px is not an integer). Polygons may
 * touch or overlap each other. Their number is not capped here (the scenario hook checks
 * NSPP_MAX_OBSTACLES). Returns 0, or 2 with a message (out of memory, internal check). */
int tb_rosmap_polygons(const tb_rosmap *m, const tb_rosmap_opts *opts, tb_rosfloor *f, char *err,
                       size_t err_len);
void tb_rosfloor_free(tb_rosfloor *f);

/* Map-frame metres -> scenario px for this floor. */
void tb_rosfloor_to_px(const tb_rosmap *m, const tb_rosfloor *f, double px_per_m, double xm, double ym,
                       double *xp, double *yp);

/* Scenario hook, before the JSON tree is read: when root has "world": {"ros_map": ...}
 * load the map (path relative to the scenario file), replace "world" by its width and
 * height, append its polygons to "obstacles", pick nspp.cell when absent, and with
 * "units": "m" convert every length and speed of the file from metres in the map frame to
 * px. `root` is a cJSON object. Returns 0 (nothing to do or done) or 2 (message in err). */
int tb_rosmap_scenario_prepare(void *root, const char *file, tb_scenario *sc, char *err, size_t err_len);

/* Scenario hook after parsing (sc complete): for a ros_map world without
 * nspp.edge_spacing, choose the extra-corner spacing (adaptive: the paper's 1 diameter
 * when the static sites leave room for the view's disk sites in NSPP_MAX_SITES and the
 * GVD connects every free area, else the next spacing that does; a spacing whose static
 * sites exceed TB_ROS_SITE_BUDGET only when none within it connects). Returns 0 or 2. */
int tb_rosmap_scenario_finish(tb_scenario *sc, char *err, size_t err_len);

/* tb_rosmap_scenario_finish's choice with its parameters: the spacings below max_factor
 * robot diameters; pass 1 in the list's order (1, 0.75, 0.5, 1.5, 2, 3, 4, 6, 8, 12, 16)
 * among those with at most site_budget static sites, pass 2 (when none of them connects
 * and site_budget < NSPP_MAX_SITES) the others from the sparsest on. Sets
 * sc->nspp.edge_spacing_px, boundary_spacing_px and sc->import. Returns 0 or 2. */
int tb_rosmap_choose_spacing(tb_scenario *sc, int site_budget, float max_factor, char *err, size_t err_len);

/* Connectivity check for sc's static floor at the largest robot radius: plans, robot
 * alone, from one point of every connected free area to sample points of the same area.
 * *plans, *failed get the counts; *sites the static sites. Returns 0, or a negative
 * nspp_status when the planner rejects the floor (capacity). */
int tb_rosmap_gvd_check(const tb_scenario *sc, float edge_spacing_px, float boundary_spacing_px, int *plans,
                        int *failed, int *sites);

/* The narrowest straight corridor (px, wall to wall) whose grid leaves a row of free
 * cells for a robot of radius_px with margin_px on a grid of cell_px: the planner
 * rasterises static obstacles dilated by radius + margin + half a cell diagonal and tests
 * cell centres, so a corridor needs 2 (r + m) + sqrt(2) cell for the dilation and one cell
 * more for a row of centres between the dilated walls: 2 (r + m) + (1 + sqrt 2) cell.
 * Narrower corridors may be closed though the robot fits (2 (r + m)); the GVD through a
 * corridor needs about 0.15 m more (measured, docs/ros-maps.md#narrow-corridors). */
/* On an imported floor (sc->import.ros) with more than TB_ROS_WINDOW_SITES static sites
 * (sc->import.static_sites) and no nspp.window of its own: nspp.window =
 * TB_ROS_WINDOW_DIAMETERS robot diameters (docs/ros-maps.md#limits-measured-today). */
void tb_rosmap_choose_window(tb_scenario *sc);

/* On an imported floor without nspp.site_offset: half of (the largest robot radius +
 * margin), so narrow corridors stay open (docs/ros-maps.md#narrow-corridors). */
void tb_rosmap_choose_site_offset(tb_scenario *sc);

double tb_rosmap_corridor_px(double radius_px, double margin_px, int cell_px);

/* Place n robots (radius_px, speed_px_s) on sc's floor: starts and goals spread over the
 * largest connected free area, every robot alone has a path. Deterministic for a seed.
 * Replaces sc->robots. Returns 0, -1 (not enough room) or -2 (a start has no path to
 * any goal left). */
int tb_rosmap_place_robots(tb_scenario *sc, int n, float radius_px, float speed_px_s, unsigned seed);

/* `testbed --import-ros floor.yaml -o scenario.json [--px-per-m N] [--robots N]
 * [--radius M] [--speck-cells N]`: write the converted scenario (px) and, beside it,
 * scenario.png (map and polygons overlaid). argv[0] is "--import-ros". Exit code:
 * 0, 2 bad input (one line, nothing written), 3 output error. */
int tb_rosmap_import_main(int argc, char **argv);

/* Write the overlay picture: the map's cells (free white, occupied black, unknown grey,
 * dropped specks red) and the polygons' outlines and fill (blue), robots' starts and
 * goals. Returns 0 or -1. */
int tb_rosmap_write_overlay(const char *png, const tb_rosmap *m, const tb_rosfloor *f, const tb_scenario *sc);

#endif
