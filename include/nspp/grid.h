/// @file grid.h
/// Integer bit occupancy grid over the world rectangle, with a static layer (fixed
/// obstacles and the workspace boundary, built once per robot radius) and a dynamic
/// layer (cleared and redrawn every tick). A cell is blocked when its bit is set in
/// either layer. Cell (cx, cy) covers [x0 + cx*cell, x0 + (cx+1)*cell) x [...] and its
/// centre is at x0 + (cx + 0.5)*cell.
#ifndef NSPP_GRID_H
#define NSPP_GRID_H

#include <nspp/types.h>

/// Which layer a rasterisation writes to.
typedef enum nspp_layer {
    NSPP_LAYER_STATIC = 0,
    NSPP_LAYER_DYNAMIC = 1
} nspp_layer;

#define NSPP_GRID_WORDS (NSPP_GRID_MAX_CELLS / 32)

/// The grid. Caller-owned; about NSPP_GRID_MAX_CELLS / 4 bytes.
typedef struct nspp_grid {
    nspp_rect world; ///< area covered, px
    int32_t cell_px; ///< cell edge, px (>= 1)
    int32_t w, h;    ///< cells across and down
    uint32_t layer[2][NSPP_GRID_WORDS];
} nspp_grid;

/// Default cell edge, px (DESIGN: 4 px).
#define NSPP_GRID_DEFAULT_CELL_PX 4

/// Set up an empty grid covering `world` with square cells of `cell_px` pixels
/// (the last row/column may stick out of the world). Both layers cleared.
/// Returns NSPP_ERR_INVALID when cell_px < 1 or the rectangle is empty,
/// NSPP_ERR_CAPACITY when ceil(w/cell) * ceil(h/cell) > NSPP_GRID_MAX_CELLS.
nspp_status nspp_grid_init(nspp_grid *g, nspp_rect world, int32_t cell_px);

/// Clear one layer. O(cells/32).
void nspp_grid_clear(nspp_grid *g, nspp_layer layer);

/// Block every cell whose centre lies in the polygon (convex or concave) or within
/// `radius` px of it. Returns NSPP_ERR_INVALID for a polygon that fails
/// nspp_geom_polygon_validate or a negative/non-finite radius, NSPP_ERR_CAPACITY for too
/// many vertices. O(bounding box cells * n).
nspp_status nspp_grid_add_polygon(nspp_grid *g, nspp_layer layer, const nspp_point *poly, int n, float radius);

/// Block every cell whose centre lies within `radius` of `c`. NSPP_ERR_INVALID for a
/// negative or non-finite radius or centre.
nspp_status nspp_grid_add_disk(nspp_grid *g, nspp_layer layer, nspp_vec c, float radius);

/// Rectangular workspace: block every cell whose centre is outside `rect` shrunk by
/// `radius` on every side. NSPP_ERR_INVALID for a negative radius.
nspp_status nspp_grid_add_boundary_rect(nspp_grid *g, nspp_layer layer, nspp_rect rect, float radius);

/// Circular workspace: block every cell whose centre is farther than R - radius from `c`.
/// NSPP_ERR_INVALID for R <= 0 or a negative radius.
nspp_status nspp_grid_add_boundary_circle(nspp_grid *g, nspp_layer layer, nspp_vec c, float R, float radius);

/// True when the cell is blocked in either layer; cells outside the grid are blocked.
bool nspp_grid_cell_blocked(const nspp_grid *g, int32_t cx, int32_t cy);

/// True when the cell containing p is free in both layers; outside the grid is not free.
bool nspp_grid_point_free(const nspp_grid *g, nspp_point p);

/// True when every cell the closed segment [a, b] touches is free (supercover: a
/// segment through a cell corner touches all the cells sharing it). Exact on integer
/// endpoints, no sampling. O(cells visited).
bool nspp_grid_segment_free(const nspp_grid *g, nspp_point a, nspp_point b);

/// Cell coordinates of p (floor division, may be outside the grid).
void nspp_grid_cell_of(const nspp_grid *g, nspp_point p, int32_t *cx, int32_t *cy);

/// Centre of cell (cx, cy), px.
nspp_vec nspp_grid_cell_centre(const nspp_grid *g, int32_t cx, int32_t cy);

#endif /* NSPP_GRID_H */
