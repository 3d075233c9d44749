/// @file gvd.h
/// Inputs and tests of the generalized Voronoi diagram (paper §3.1; the sites and GVD
/// steps of docs/planner.md): the Voronoi corners (sites) of one robot's view, and the free-space
/// predicate that decides which Voronoi edges survive (GVD links), which navigation
/// points the start and target can see, and which shortcuts Algorithm 1 may take.
///
/// Free space of one view (`nspp_gvd_space`):
/// - static obstacles and the workspace boundary: the grid's static layer, rasterised
///   with clearance radius + margin + half a cell diagonal, so a segment whose cells are
///   all free keeps at least radius + margin from every static obstacle, exactly;
/// - disks (moving obstacles, higher-priority robots): exact segment-to-disk distance
///   >= disk radius + robot radius + margin, after a bounding-box prefilter;
/// - escape (docs/paper.md#escape-from-margins): a segment leaving the start may pass through a disk that
///   contains the start if the distance to that disk's centre does not decrease along it;
/// - grid slack: when the start (or target) lies in a blocked cell (the cell-centre
///   raster is up to half a diagonal conservative, and a robot tracking a tight path
///   ends up there), segments from or to it are checked exactly against the polygons
///   and the boundary instead: clearance >= radius + margin, or, for a start already
///   closer than that, no closer than the start is (escape, never shrinking obstacles);
/// - narrow gaps (docs/paper.md#narrow-gaps, only with `narrow_gaps` set and
///   NSPP_GVD_NARROW_GAPS compiled in): after nspp_gvd_build kept a piece the grid rejects,
///   a segment the grid rejects whose bounding box meets those pieces' box is free when it
///   is exactly radius + margin clear of the polygons and the boundary (disks as always).
#ifndef NSPP_GVD_H
#define NSPP_GVD_H

#include <nspp/types.h>
#include <nspp/grid.h>
#include <nspp/map.h>
#include <nspp/graph.h>
#include <nspp/voronoi.h>

/// Free space of one robot's view. Fill with nspp_gvd_space_init (pointers, and per disk its
/// dilated radius and box: the tests read them for every segment).
typedef struct nspp_gvd_space {
    const nspp_map *map;     ///< static obstacles, for the exact slack pieces
    const nspp_grid *grid;   ///< static layer (clearance radius + margin + half diagonal)
    const nspp_disk *disks;  ///< view disks, their own radii
    int n_disks;
    float clear_px;          ///< radius + margin: required clearance to everything
    nspp_point start, goal;  ///< endpoints with the escape / slack rules
    bool start_slack;        ///< start's cell blocked in the grid
    bool goal_slack;         ///< goal's cell blocked in the grid
    float start_clear_px;    ///< exact static clearance of the start (min with clear_px)
    int start_inside;        ///< disks whose dilated radius holds the start (0: the escape is off)
    uint32_t inside_bits[(NSPP_MAX_DISKS + 31) / 32]; ///< bit k % 32 of word k / 32: start inside disk k
    int n_tests;             ///< segment tests made (statistics; mutable)
    bool narrow_gaps;        ///< keep grid-rejected pieces exactly clear (docs/paper.md#narrow-gaps);
                             ///< false after nspp_gvd_space_init, the planner sets it unless paper_strict
    bool narrow_any;         ///< nspp_gvd_build kept such a piece: narrow_box holds them all
    float narrow_box[4];     ///< x0, x1, y0, y1 of the pieces kept that way (mutable)
    float disk_r[NSPP_MAX_DISKS];      ///< disk k's radius + clear_px
    float disk_box[NSPP_MAX_DISKS][4]; ///< its box x - R, x + R, y - R, y + R (prefilter)
} nspp_gvd_space;

/// Set up the free space of one view. `disks` may be NULL when n_disks is 0.
/// O(disks + polygon vertices).
void nspp_gvd_space_init(nspp_gvd_space *s, const nspp_map *map, const nspp_grid *grid, const nspp_disk *disks,
                     int n_disks, float clear_px, nspp_point start, nspp_point goal);

/// True when the robot may drive the segment a -> b in this view (rules above).
/// O(disks + cells crossed); polygons only for slack pieces at the endpoints.
bool nspp_gvd_segment_free(nspp_gvd_space *s, nspp_point a, nspp_point b);

/// Same as nspp_gvd_segment_free with the signature of nspp_shortcut_free_fn.
bool nspp_gvd_segment_free_cb(void *space, nspp_point a, nspp_point b);

/// Exact distance from p to the nearest static obstacle or the workspace boundary, px:
/// 0 inside an obstacle, negative outside the world (by how far). O(polygon vertices).
float nspp_gvd_static_clearance(const nspp_map *map, nspp_vec p);

/// Exact clearance of the segment [a, b] to the static obstacles and the boundary, px
/// (minimum over the segment; 0 when it touches or enters an obstacle). O(vertices).
float nspp_gvd_segment_static_clearance(const nspp_map *map, nspp_vec a, nspp_vec b);

/// Static sites (paper §3.1, Fig. 2c), placed once per robot radius:
/// - every obstacle vertex, moved `dist_px` out of the obstacle: a convex corner along
///   the outer angle bisector (a point on the rounded corner of the dilated polygon), a
///   concave (reflex) or flat corner to the mitre point of the offset edges
///   (dist / cos(half the turn), capped at 3 * dist);
/// - extra corners on every obstacle edge, on the edge offset by dist_px, equally spaced
///   at most `edge_spacing_px` apart (ends excluded);
/// - extra corners on the workspace boundary shrunk by dist_px, at most
///   `boundary_spacing_px` apart (rectangle: its four corners included; circle: equal arcs).
/// Sites are rounded to integers; those outside the map bounds are dropped.
/// Appends to sites[*n ...]. Returns NSPP_OK, NSPP_ERR_CAPACITY (more than `max` sites:
/// sites[0 .. max) are written and *n is the count that was needed; INT32_MAX when one
/// edge or the circle alone would need more than 2^20 sites at this spacing, or the count
/// passes 2^24: a spacing of 1e-9 px is a capacity error, not an overflow),
/// NSPP_ERR_INVALID (spacing <= 0 or NaN, dist_px < 0 or not finite, bad polygon).
nspp_status nspp_gvd_sites_static(const nspp_map *map, float dist_px, float edge_spacing_px,
                                  float boundary_spacing_px, nspp_point *sites, int max, int *n);

/// Dynamic sites: `per_disk` points equally spaced on a circle of radius
/// disk.r + extra_px around each disk (first one at angle 0), rounded, those outside
/// `bounds` dropped. Appends to sites[*n ...]. NSPP_ERR_CAPACITY as above (*n needed),
/// NSPP_ERR_INVALID for a non-finite disk or per_disk < 0.
nspp_status nspp_gvd_sites_disks(const nspp_disk *disks, int n_disks, float extra_px, int per_disk,
                                 nspp_rect bounds, nspp_point *sites, int max, int *n);

/// The Voronoi diagram the GVD stage reads, as arrays in nspp_voronoi's edge format (the
/// planner passes its nspp_voronoi's own arrays; tests pass brute-force diagrams). Plain
/// arrays, not accessors: the stage reads every edge once or twice per plan.
typedef struct nspp_diagram {
    int n_vertices;                 ///< vertices 0 .. n_vertices-1 (clipped ends included)
    int n_edges;                    ///< edges 0 .. n_edges-1 (Voronoi edges: the links' candidates)
    const nspp_vec *vertices;       ///< vertex positions, px
    const nspp_voronoi_edge *edges; ///< end vertices (< 0: none) and the two sites of each edge
    /// Optional (both NULL or both set): the edge ids of site i's cell are
    /// cell_edges[cell_start[i] .. cell_start[i + 1] - 1]; an id may be >= n_edges (a
    /// border edge, also in `edges`). Without them, attach finds the cell by scanning
    /// every edge.
    const nspp_vor_index *cell_start;
    const nspp_vor_index *cell_edges;
} nspp_diagram;

/// Bitset words for one flag per graph node.
#define NSPP_GVD_BITSET_WORDS ((NSPP_GRAPH_MAX_NODES + 31) / 32)

/// GVD pruning (the GVD step of docs/planner.md): node i of `g` becomes diagram vertex i, rounded to
/// an integer point (the path is integer); edge (u, v) becomes link u-v when the segment
/// between the rounded ends is free in `s`. Cheap tests first: a vertex whose cell is
/// blocked or that lies inside a dilated disk kills its edges without a segment walk.
/// With `s->narrow_gaps` (docs/paper.md#narrow-gaps): a vertex in a blocked cell with a free
/// 4-neighbour cell lives when it is exactly radius + margin clear of the static
/// obstacles, and an edge the grid rejects is kept when its exact test (disks, then
/// polygons and boundary) passes; s->narrow_box grows by each such edge (O(polygon
/// vertices) per exact test).
/// Sets bit i of `nav` for every vertex with a kept link (a navigation point); `scratch`
/// is a bitset of the same size used internally. Resets `g` first.
/// Writes the number of kept links to *n_kept. O(vertices * disks + edges * cells).
/// Returns NSPP_OK or NSPP_ERR_CAPACITY (vertices > NSPP_GRAPH_MAX_NODES - 2 or links).
nspp_status nspp_gvd_build(nspp_graph *g, nspp_gvd_space *s, const nspp_diagram *d, uint32_t *nav, uint32_t *scratch,
                           int *n_kept);

/// Attach (docs/paper.md#goal-attach): link node `node` (at g->pt[node]) to the navigation
/// points it can see: the vertices of the cell of site `site` (-1: none) and every
/// navigation point within `radius_px`; if none of those is visible, every navigation
/// point. `to_node` false: segments node -> nav (a start); true: nav -> node (a target),
/// so the free-space rules for start and target apply. `scratch` as in nspp_gvd_build.
/// Writes the number of links added to *n_links. O(edges + vertices * cells).
/// Returns NSPP_OK, NSPP_ERR_CAPACITY (more than max_links visible, or the graph's link
/// capacity), NSPP_ERR_NO_PATH (no navigation point visible; nothing added).
nspp_status nspp_gvd_attach(nspp_graph *g, nspp_gvd_space *s, const nspp_diagram *d, const uint32_t *nav,
                            uint32_t *scratch, int node, int site, bool to_node, float radius_px, int max_links,
                            int *n_links);

/// Nearest integer point of a float point (half away from zero).
nspp_point nspp_gvd_round(nspp_vec v);

#endif /* NSPP_GVD_H */
