/// @file grid.h
/// Integer bit occupancy grid over the world rectangle, with a static layer (fixed
/// obstacles and the workspace boundary, built once per robot radius) and a dynamic
/// layer (cleared and redrawn every tick). A cell is blocked when its bit is set in
/// either layer. Cell (cx, cy) covers [x0 + cx*cell, x0 + (cx+1)*cell) x [...] and its
/// centre is at x0 + (cx + 0.5)*cell. Bit of cell (cx, cy): index cy*w + cx, word
/// index >> 5, bit index & 31.
///
/// Rasterisation rule: a cell is blocked exactly when its CENTRE lies in the dilated
/// shape (inside it, or at distance <= radius). Decided in float on coordinates taken
/// relative to the centre (exact integers or halves), so ties at distance == radius are
/// exact whenever radius^2 and the squared lengths involved are exact in float (integer
/// or half-integer radii, maps up to a few thousand px); otherwise within one float ulp.
///
/// Segment rule: nspp_grid_segment_free treats cells as CLOSED squares: a segment touches
/// every cell it meets, including cells it only grazes at a corner or along an edge
/// (point_free uses the half-open cell that contains the point).
#ifndef NSPP_GRID_H
#define NSPP_GRID_H

#include <nspp/types.h>

/// Which layer a rasterisation writes to. With NSPP_GRID_LAYERS 1 (config.h) only the
/// static layer is built: every nspp_grid_add_* on NSPP_LAYER_DYNAMIC returns
/// NSPP_ERR_CAPACITY and writes nothing, nspp_grid_clear on it does nothing.
typedef enum nspp_layer {
    NSPP_LAYER_STATIC = 0,
    NSPP_LAYER_DYNAMIC = 1
} nspp_layer;

#define NSPP_GRID_WORDS (NSPP_GRID_MAX_CELLS / 32)

/// The grid. Caller-owned; sizeof = 28 + NSPP_GRID_LAYERS * NSPP_GRID_MAX_CELLS / 8 bytes
/// (16 412 B at the default 65 536 cells and 2 layers). Fields are read-only for callers
/// (set by nspp_grid_init).
typedef struct nspp_grid {
    nspp_rect world; ///< area covered, px
    int32_t cell_px; ///< cell edge, px (>= 1)
    int32_t w, h;    ///< cells across and down
    uint32_t layer[NSPP_GRID_LAYERS][NSPP_GRID_WORDS]; ///< [NSPP_LAYER_STATIC], [NSPP_LAYER_DYNAMIC] if built
#if NSPP_GRID_EXTERNAL
    const uint32_t *ext; ///< NULL, or the static layer's words read in place (nspp_grid_view)
#endif
} nspp_grid;

/// Default cell edge, px (4 px).
#define NSPP_GRID_DEFAULT_CELL_PX 4

/// Widest and tallest grid, px (cells across times cell_px), that the 32-bit segment walk
/// handles: 2^14. Larger grids use the int64 walk, or are NSPP_ERR_RANGE when
/// NSPP_GRID_WIDE is 0 (config.h).
#define NSPP_GRID_SPAN_LIMIT 16384

/// Set up an empty grid covering `world` with square cells of `cell_px` pixels
/// (the last row/column may stick out of the world). Both layers cleared. O(capacity/32).
/// Returns NSPP_ERR_INVALID when cell_px < 1 or the rectangle is empty,
/// NSPP_ERR_RANGE when a world coordinate, the world's width or height, or cell_px
/// exceeds NSPP_GEOM_MAX_COORD (keeps the exact segment walk inside int64), or, when
/// NSPP_GRID_WIDE is 0, when ceil(w/cell) * cell or ceil(h/cell) * cell exceeds
/// NSPP_GRID_SPAN_LIMIT px,
/// NSPP_ERR_CAPACITY when ceil(w/cell) * ceil(h/cell) > NSPP_GRID_MAX_CELLS,
/// NSPP_ERR_CONFIG when the caller's sizeof(nspp_grid) is not the library's (another
/// configuration: NSPP_CONFIG_SIZEOF, types.h; the macro passes it).
/// On error *g is untouched, except after NSPP_ERR_CAPACITY: g->w and g->h then hold the
/// cell counts it needed (so the caller can name them) and the grid stays unusable.
nspp_status nspp_grid_init(nspp_grid *g, nspp_rect world, int32_t cell_px, size_t sizeof_grid);
#define nspp_grid_init(g, world, cell_px) nspp_grid_init((g), (world), (cell_px), NSPP_CONFIG_SIZEOF(nspp_grid))

#if NSPP_GRID_EXTERNAL
/// Make `g` a grid over `world` at `cell_px` whose static layer is `words[0 .. n_words)`,
/// read in place (e.g. a compiled floor in flash, docs/scale.md#the-compiled-floor; it
/// must outlive the grid and stay unchanged): same bit layout as the grid's own layer
/// (cell (cx, cy) is bit cy * w + cx). NSPP_GRID_MAX_CELLS does not bound it (with
/// NSPP_GRID_LAYERS 1), so a firmware can keep the grid's own layer at a few words.
/// Drawing into or clearing its static layer is a programmer error (NSPP_ASSERT / no-op);
/// the dynamic layer (NSPP_GRID_LAYERS 2) is the grid's own and cleared.
/// Returns NSPP_OK, nspp_grid_init's NSPP_ERR_INVALID / NSPP_ERR_RANGE, NSPP_ERR_INVALID
/// when n_words < ceil(w * h / 32), NSPP_ERR_CAPACITY when there is a dynamic layer and
/// w * h > NSPP_GRID_MAX_CELLS (g->w, g->h then hold the cells it needed, the grid stays
/// unusable), NSPP_ERR_CONFIG as nspp_grid_init. O(dynamic words).
nspp_status nspp_grid_view(nspp_grid *g, nspp_rect world, int32_t cell_px, const uint32_t *words, int32_t n_words,
                           size_t sizeof_grid);
#define nspp_grid_view(g, world, cell_px, words, n_words)                                                             \
    nspp_grid_view((g), (world), (cell_px), (words), (n_words), NSPP_CONFIG_SIZEOF(nspp_grid))

/// The static layer's words (the grid's own or its view's) and their count in use,
/// ceil(w * h / 32), in *n_words (may be NULL). For writing a compiled floor.
const uint32_t *nspp_grid_static_words(const nspp_grid *g, int32_t *n_words);
#endif

/// Clear one layer (the words in use). O(cells/32).
void nspp_grid_clear(nspp_grid *g, nspp_layer layer);

/// Block every cell whose centre lies in the polygon (convex or concave) or within
/// `radius` px of it (a centre on the boundary counts). Only the cells of the dilated
/// bounding box, clamped to the grid, are visited; parts outside the grid are ignored.
/// Returns the status of nspp_geom_polygon_validate when it fails (NSPP_ERR_INVALID,
/// NSPP_ERR_CAPACITY for more than NSPP_MAX_POLY_VERTICES, NSPP_ERR_RANGE), and
/// NSPP_ERR_INVALID for a negative or non-finite radius; nothing is written then.
/// O(n^2) validation + O(bounding box cells * n).
nspp_status nspp_grid_add_polygon(nspp_grid *g, nspp_layer layer, const nspp_point *poly, int n, float radius);

/// Block every cell whose centre lies within `radius` of `c` (distance <= radius; radius
/// 0 blocks the cell whose centre is exactly c). Scans the disk's bounding box clamped to
/// the grid. NSPP_ERR_INVALID for a negative or non-finite radius or centre.
nspp_status nspp_grid_add_disk(nspp_grid *g, nspp_layer layer, nspp_vec c, float radius);

/// Rectangular workspace: block every cell whose centre is at distance <= `radius` from
/// the outside of `rect` (i.e. not strictly inside `rect` shrunk by `radius`). O(cells).
/// NSPP_ERR_INVALID for a negative or non-finite radius or an empty rect.
nspp_status nspp_grid_add_boundary_rect(nspp_grid *g, nspp_layer layer, nspp_rect rect, float radius);

/// Circular workspace: block every cell whose centre is at distance >= R - radius from
/// `c` (all cells when radius >= R). O(cells).
/// NSPP_ERR_INVALID for R <= 0, a negative radius, or a non-finite value.
nspp_status nspp_grid_add_boundary_circle(nspp_grid *g, nspp_layer layer, nspp_vec c, float R, float radius);

/// True when the cell is blocked in either layer; cells outside the grid are blocked.
bool nspp_grid_cell_blocked(const nspp_grid *g, int32_t cx, int32_t cy);

/// True when the cell containing p is free in both layers; outside the grid is not free.
bool nspp_grid_point_free(const nspp_grid *g, nspp_point p);

/// True when every closed cell the closed segment [a, b] touches is free (supercover: a
/// segment through a cell corner touches all four cells sharing it, one running along a
/// grid line touches the cells on both sides, an endpoint on a line touches both).
/// Touching a cell outside the grid (e.g. an endpoint on the grid's outer edge) is not
/// free. Exact integer walk (int32 comparisons up to NSPP_GRID_SPAN_LIMIT px, int64
/// beyond; no division per cell, no sampling);
/// a == b tests the closed cells containing the point. O(cells visited), stops at the
/// first blocked cell.
bool nspp_grid_segment_free(const nspp_grid *g, nspp_point a, nspp_point b);

/// Cell coordinates of p (floor division, may be outside the grid).
void nspp_grid_cell_of(const nspp_grid *g, nspp_point p, int32_t *cx, int32_t *cy);

/// Centre of cell (cx, cy), px.
nspp_vec nspp_grid_cell_centre(const nspp_grid *g, int32_t cx, int32_t cy);

#endif /* NSPP_GRID_H */
