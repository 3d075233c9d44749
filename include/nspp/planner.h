/// @file planner.h
/// One robot's NSPP planner (paper §3.1-3.2, docs/planner.md): dilate the
/// obstacles in this robot's view, place the Voronoi corners, build the Voronoi
/// diagram, keep its free edges (the GVD), attach start and target, run Dijkstra and
/// shorten the route with Algorithm 1.
#ifndef NSPP_PLANNER_H
#define NSPP_PLANNER_H

#include <nspp/types.h>
#include <nspp/map.h>
#include <nspp/grid.h>
#include <nspp/graph.h>
#include <nspp/voronoi.h>
#include <nspp/roadmap.h>

/// Phases of one plan, reported to nspp_planner_def.phase_hook as each begins.
typedef enum nspp_planner_phase {
    NSPP_PHASE_SITES = 0,   ///< dynamic sites (disks, own centre) appended to the static ones
    NSPP_PHASE_VORONOI,     ///< Fortune's sweep
    NSPP_PHASE_PRUNE,       ///< GVD: free Voronoi edges become links
    NSPP_PHASE_ATTACH,      ///< start and target linked to visible navigation points
    NSPP_PHASE_DIJKSTRA,    ///< shortest route over the GVD
    NSPP_PHASE_SHORTCUT,    ///< Algorithm 1 and the hysteresis check
    NSPP_PHASE_DONE,        ///< plan finished (any status)
    NSPP_PHASE_COUNT
} nspp_planner_phase;

/// The compile-time capacities (config.h, graph.h) a plan or a planner init can run out of.
typedef enum nspp_limit {
    NSPP_LIMIT_NONE = 0,
    NSPP_LIMIT_OBSTACLES,     ///< NSPP_MAX_OBSTACLES: polygons in the map
    NSPP_LIMIT_POLY_VERTICES, ///< NSPP_MAX_POLY_VERTICES: vertices of one polygon
    NSPP_LIMIT_GRID_CELLS,    ///< NSPP_GRID_MAX_CELLS: cells of the occupancy grid
    NSPP_LIMIT_SITES,         ///< NSPP_MAX_SITES: static sites (init) or all sites of a view (plan)
    NSPP_LIMIT_WINDOW_SITES,  ///< NSPP_MAX_WINDOW_SITES: sites of a windowed plan (window_px > 0)
    NSPP_LIMIT_DISKS,         ///< NSPP_MAX_DISKS: disks in a view
    NSPP_LIMIT_GRAPH_NODES,   ///< NSPP_GRAPH_MAX_NODES: Voronoi vertices + start + target
    NSPP_LIMIT_GRAPH_LINKS,   ///< NSPP_GRAPH_MAX_LINKS: GVD and attach links
    NSPP_LIMIT_ATTACH,        ///< NSPP_MAX_ATTACH: attach links of the start or the target
    NSPP_LIMIT_PATH,          ///< NSPP_MAX_PATH: points of the final path
    NSPP_LIMIT_ROADMAP_NODES, ///< NSPP_ROADMAP_MAX_NODES: navigation points of the static roadmap (init)
    NSPP_LIMIT_ROADMAP_LINKS, ///< NSPP_ROADMAP_MAX_LINKS: links of the static roadmap (init)
    NSPP_LIMIT_COUNT
} nspp_limit;

/// Which capacity a planner ran out of and how much it needed, so a caller can say
/// `sites: 824 needed, NSPP_MAX_SITES 512` (nspp_limit_what, nspp_limit_name,
/// nspp_limit_value) instead of a bare NSPP_ERR_CAPACITY. Plain data in the planner's
/// workspace: no globals, no formatting in the library.
typedef struct nspp_capacity_info {
    nspp_limit limit; ///< NSPP_LIMIT_NONE: no capacity error since nspp_planner_init
    int32_t needed;   ///< count needed; a lower bound when at_least (INT32_MAX: more)
    bool at_least;    ///< the stage stopped at the limit, so at least `needed` were needed
} nspp_capacity_info;

/// The config.h constant's name ("NSPP_MAX_SITES"); "none" / "unknown" otherwise. Static.
const char *nspp_limit_name(nspp_limit limit);
/// What it counts ("sites", "grid cells", ...). Static string.
const char *nspp_limit_what(nspp_limit limit);
/// The constant's value in this build (0 for none / unknown).
long nspp_limit_value(nspp_limit limit);

/// Called at the start of each phase (benchmarks time phases with it). Must not call
/// back into the planner.
typedef void (*nspp_planner_phase_hook)(void *ctx, nspp_planner_phase phase);

#if NSPP_ROADMAP_MAX_NODES > 0
/// True (a constant expression, not for #if) where the cost-to-go's search heap
/// (NSPP_ROADMAP_GOAL_WORK graph ids, used only while it runs, before the plan's diagram is
/// built) fits the Voronoi workspace's scratch, idle then (nspp_voronoi_scratch): no RAM of
/// its own. Else the planner keeps it (rm_work).
#define NSPP_PLANNER_GOAL_IN_VORONOI                                                                               \
    ((long)sizeof(nspp_graph_index) * NSPP_ROADMAP_GOAL_WORK((long)NSPP_ROADMAP_MAX_NODES) <= NSPP_VORONOI_SCRATCH_BYTES)
#endif

#if NSPP_ROADMAP_MAX_NODES > 0 && NSPP_GRID_EXTERNAL
/// 1 where a planner can take its static layer from a compiled floor (nspp_floor_load).
#define NSPP_PLANNER_FLOOR 1
/// The compiled floor: a windowed planner's static layer, the static grid's words and
/// the static sites with their roadmap-bucket index, as a read-only view of a blob
/// (nspp_floor_load; docs/scale.md#the-compiled-floor). With it (nspp_planner_def.floor)
/// init rasterises nothing and places no site: the grid reads its static layer in place
/// (nspp_grid_view) and the window takes its static sites from here, so RAM holds only
/// one window's diagram and graph (NSPP_MAX_SITES, NSPP_MAX_WINDOW_SITES sized by the
/// window, docs/firmware.md#a-real-floor).
typedef struct nspp_floor {
    int n_sites;                   ///< static sites
    float radius_px, margin_px;    ///< the planner's radius and margin it was compiled for
    int32_t cell_px;               ///< grid cell, px
    nspp_rect bounds;              ///< the map's bounds
    uint32_t map_key;              ///< nspp_roadmap_map_key of the map and site spacings
    int32_t grid_w, grid_h;        ///< grid cells across and down
    int32_t n_words;               ///< static layer words, ceil(grid_w * grid_h / 32)
    const uint32_t *words;         ///< the static layer (nspp_grid bit layout)
    const nspp_point *site;        ///< n_sites static sites, in the order init places them
    const nspp_graph_index *order; ///< n_sites site ids by roadmap bucket
    const nspp_graph_index *bucket; ///< NSPP_ROADMAP_BUCKETS^2 + 1: bucket k holds order[bucket[k] .. bucket[k+1])
} nspp_floor;
#else
#define NSPP_PLANNER_FLOOR 0
#endif

/// Tunables of one planner; get them from nspp_planner_def_default() and change fields
/// by name. Lengths in px.
typedef struct nspp_planner_def {
    float radius_px;           ///< robot radius L (> 0); default 20 (paper §4.1)
    float margin_px;           ///< safety margin added to every dilation (>= 0); default 2
    int32_t cell_px;           ///< grid cell edge (>= 1); default 4
    float boundary_spacing_px; ///< extra corners on the workspace boundary; 0: 2 diameters (paper §3.1)
    float edge_spacing_px;     ///< extra corners on obstacle edges; 0: 1 diameter (paper §3.1)
    int disk_sites;            ///< sites around each disk in the view (>= 0); default 8
    bool own_site;             ///< site at the robot's own centre (paper Fig. 3e-f); default true
    float hysteresis_px;       ///< keep the previous path while free and at most this much longer; default 4
    float attach_radius_px;    ///< attach to navigation points this close (besides the own cell); 0: 3 diameters
    bool paper_strict;         ///< literal paper: no straight-segment-first, no escape, no hysteresis,
                               ///< attach to the own cell only; default false
    float window_px;           ///< 0 (default): every plan's diagram covers the map (the paper). > 0: the
                               ///< diagram covers the box of start and goal grown by this much, with the
                               ///< static sites and disk sites inside it (>= 1 px); no route there: the full
                               ///< diagram (docs/scale.md). Needs NSPP_MAX_WINDOW_SITES > 0. With the
                               ///< roadmap compiled in (NSPP_ROADMAP_MAX_NODES > 0, roadmap.h), init also
                               ///< builds the static roadmap, and a long leg (goal more than window_px
                               ///< from the start on an axis) is spliced: the local GVD in the box of the
                               ///< start grown by window_px, the roadmap's cost-to-go beyond it
                               ///< (docs/scale.md#the-static-roadmap).
    float site_offset_px;      ///< 0 (default): static sites on the grid's dilated outline (radius +
                               ///< margin + half a cell diagonal out, the paper's dilated obstacles).
                               ///< > 0: this far out from the obstacles and the boundary; half of
                               ///< radius + margin keeps the diagram on the centre line of a corridor
                               ///< only a little wider than the robot (docs/paper.md#site-offset;
                               ///< the testbed's imported floors use it), and a plan without a route
                               ///< is made again without the own site (docs/paper.md#own-site-retry)
    bool narrow_gaps;          ///< false (default): the grid alone decides which Voronoi pieces are free.
                               ///< true (and not paper_strict, NSPP_GVD_NARROW_GAPS compiled in): a
                               ///< vertex or edge the grid's half-cell slack rejects is kept when it is
                               ///< exactly radius + margin clear of the static obstacles, and sight tests
                               ///< near such pieces are exact (docs/paper.md#narrow-gaps)
    nspp_planner_phase_hook phase_hook; ///< optional (NULL), see nspp_planner_phase_hook
    void *hook_ctx;            ///< passed to phase_hook
#if NSPP_ROADMAP_MAX_NODES > 0
    /// NULL (default): a windowed planner builds its static roadmap at init. Else a
    /// roadmap compiled for this map and def (nspp_roadmap_load, a view into flash, used
    /// in place; must outlive the planner): init checks its radius, margin, cell, bounds
    /// and nspp_roadmap_map_key (NSPP_ERR_CONFIG when they differ) and builds nothing.
    const struct nspp_roadmap *roadmap;
#endif
#if NSPP_PLANNER_FLOOR
    /// NULL (default): init builds the static grid and sites. Else a compiled floor for
    /// this map and def (nspp_floor_load, used in place; must outlive the planner), for a
    /// windowed planner (window_px > 0): init checks it as def.roadmap (NSPP_ERR_CONFIG)
    /// and views its grid and sites (docs/scale.md#the-compiled-floor).
    const struct nspp_floor *floor;
#endif
} nspp_planner_def;

/// Counts of the last plan (per phase) for display and benchmarks.
typedef struct nspp_planner_stats {
    nspp_status status;   ///< result of the last plan
    int n_static_sites;   ///< sites placed by nspp_planner_init
    int n_sites;          ///< all sites of the last diagram (static + disks + own)
    int n_vertices;       ///< Voronoi vertices
    int n_edges;          ///< Voronoi edges (border edges excluded)
    int n_kept;           ///< GVD links (free Voronoi edges)
    int n_attach_start;   ///< links from the start
    int n_attach_goal;    ///< links to the target
    int n_route;          ///< Dijkstra route points (start and target included)
    int n_path;           ///< final path points
    int n_tests;          ///< segment tests made
    float route_len_px;   ///< Dijkstra route length
    float path_len_px;    ///< final path length
    bool straight;        ///< the straight segment start -> target was free (no diagram built)
    bool escape;          ///< the start was inside a dilated disk (escape rule used)
    bool slack;           ///< start or target in a blocked grid cell (exact slack tests used)
    bool kept_prev;       ///< the previous path was kept (hysteresis)
    bool windowed;        ///< the last diagram covered a window, not the map (window_px)
    bool spliced;         ///< the last plan was spliced into the static roadmap (window_px, long leg)
    bool own_site_retry;  ///< no route with the own site: planned again without it (docs/paper.md#own-site-retry)
    bool fell_back;       ///< windowed: no route in the window, so the full diagram was planned
    bool full_skipped;    ///< windowed: no route in the window, and the full diagram was not tried
                          ///< (nspp_planner_full_fallback off; docs/paper.md#full-diagram-retry)
    int n_exits;          ///< spliced: roadmap nodes linked into the window's graph as exits
    int n_roadmap_nodes;  ///< navigation points of the static roadmap (0: none built)
} nspp_planner_stats;

/// One robot radius's planner: static grid layer and static sites built once by
/// nspp_planner_init, per-plan Voronoi diagram, GVD graph and search workspace.
/// Caller-owned (static storage on firmware); no pointers into it escape except the
/// read accessors below. sizeof(nspp_planner), measured:
/// - defaults (NSPP_MAX_SITES 512, NSPP_GRID_MAX_CELLS 65536): 219 128 bytes on the
///   Cortex-M4F (`make firmware` prints it); every agent owns one (agent.h);
/// - the warehouse capacities (WAREHOUSE_CAPS in the Makefile: NSPP_MAX_SITES 16 384,
///   NSPP_GRID_MAX_CELLS 6 291 456, NSPP_GRID_LAYERS 1, docs/scale.md#memory-per-agent):
///   9 881 080 bytes on the 64-bit host (tools/nspp_ram.sh prints it member by member),
///   1.1 MB of it the static roadmap and its cost-to-go (roadmap.h); a planner given the
///   static layer and roadmap of another (nspp_planner_floor_view) writes only a window's
///   part of it;
/// - NSPP_MAX_SITES 256, NSPP_GRID_MAX_CELLS 48416 (880 x 880 at 4 px): 114 976 bytes on a
///   64-bit host (voronoi 61 384, graph 19 656, grid 12 132, the rest sites, routes, flags
///   and the roadmap; bench/bench_planner prints it);
/// - the firmware configuration (firmware/nspp_fw_config.h: 224 sites, one grid layer, the
///   narrow Voronoi without cells, no window): 55 488 bytes.
/// The paper's maps need at most 199 sites (fig12b with 8 robots in view: 134 static +
/// 8 x 8 disk sites + own centre), so NSPP_MAX_SITES 224 covers them with room.
/// The grid's dynamic layer (half the grid) is unused by the planner (disks are checked
/// exactly).
typedef struct nspp_planner {
    nspp_planner_def def;
    const nspp_map *map;
    float clear_px;       ///< radius + margin: the clearance every path keeps
    float grid_clear_px;  ///< clear_px + half a cell diagonal: grid dilation
    int n_static_sites;
    int n_sites;
    int start_node, goal_node; ///< graph ids of start and target in the last plan (-1: none)
    int n_route;
    nspp_planner_stats stats;
    nspp_capacity_info cap; ///< the last capacity error (nspp_planner_capacity)
    nspp_point sites[NSPP_MAX_SITES];
#if NSPP_MAX_WINDOW_SITES > 0
    nspp_rect wbox;                           ///< the window of the last windowed plan
#if NSPP_AGENT_FULL_RETRY
    bool full_off;                            ///< no full-diagram fallback (nspp_planner_full_fallback)
#endif
#if NSPP_AGENT_STUCK_WINDOW && NSPP_ROADMAP_MAX_NODES > 0
    bool splice_off;                          ///< no splice: long legs in the leg's window (nspp_planner_splice)
#endif
    nspp_point wsites[NSPP_MAX_WINDOW_SITES]; ///< the sites of a windowed plan's diagram
#endif
#if NSPP_ROADMAP_MAX_NODES > 0
    nspp_roadmap rm;           ///< the static roadmap (a view: of rm_store or of def.roadmap's blob)
#if NSPP_ROADMAP_BUILD
    nspp_roadmap_store rm_store; ///< the arrays of a roadmap built by init (window_px > 0, no def.roadmap)
#endif
    nspp_roadmap_goal rm_goal; ///< its cost-to-go to the current leg goal
    /// The cost-to-go's heap when it does not fit the Voronoi scratch (one id when it does).
    nspp_graph_index rm_work[NSPP_PLANNER_GOAL_IN_VORONOI ? 1 : NSPP_ROADMAP_GOAL_WORK(NSPP_ROADMAP_MAX_NODES)];
    float exit_cost[NSPP_ROADMAP_EXITS];              ///< a splice's exits: cost-to-go from each
    nspp_graph_index exit_rm[NSPP_ROADMAP_EXITS];     ///< and its roadmap node
    nspp_graph_index site_order[NSPP_MAX_SITES];      ///< static site ids by roadmap bucket
    nspp_graph_index site_bucket[NSPP_ROADMAP_BUCKETS * NSPP_ROADMAP_BUCKETS + 1]; ///< bucket k: site_order[k ..]
#endif
    uint32_t nav[(NSPP_GRAPH_MAX_NODES + 31) / 32];     ///< navigation-point flags
    uint32_t scratch[(NSPP_GRAPH_MAX_NODES + 31) / 32];
    nspp_graph_index route[NSPP_GRAPH_MAX_NODES];               ///< last Dijkstra route (graph ids)
    nspp_graph_index route2[NSPP_GRAPH_MAX_NODES];              ///< the search from the target (scratch)
    nspp_grid grid;
    nspp_voronoi vd;
    nspp_graph graph;
} nspp_planner;

/// Paper defaults: radius 20, margin 2, cell 4, spacings derived (2 and 1 diameters),
/// 8 sites per disk, own site on, hysteresis 4 px, attach radius derived, not strict.
nspp_planner_def nspp_planner_def_default(void);

/// Build the static layer for `map`: the grid (obstacles dilated by radius + margin +
/// half a cell diagonal, the boundary rectangle or circle dilated inwards by the same)
/// and the static sites (nspp_gvd_sites_static at that distance). Once per radius.
/// `map` must outlive the planner. O(grid cells * polygon vertices).
/// Returns NSPP_OK, NSPP_ERR_INVALID (bad def values, empty bounds, bad polygon),
/// NSPP_ERR_CAPACITY (grid cells > NSPP_GRID_MAX_CELLS, obstacles > NSPP_MAX_OBSTACLES,
/// polygon vertices > NSPP_MAX_POLY_VERTICES, sites > NSPP_MAX_SITES; which one and how
/// many were needed: nspp_planner_capacity), NSPP_ERR_RANGE (polygon coordinates),
/// NSPP_ERR_CONFIG (the caller's sizeof(nspp_planner) is not the library's: another
/// configuration; NSPP_CONFIG_SIZEOF, types.h; or def->roadmap was compiled for another
/// radius, margin, cell or map). With window_px > 0 it also builds the static roadmap,
/// or takes def->roadmap (docs/scale.md#the-compiled-roadmap); with NSPP_ROADMAP_BUILD 0
/// and no def->roadmap a windowed planner is NSPP_ERR_INVALID.
nspp_status nspp_planner_init(nspp_planner *p, const nspp_planner_def *def, const nspp_map *map,
                              size_t sizeof_planner);
#define nspp_planner_init(p, def, map) nspp_planner_init((p), (def), (map), NSPP_CONFIG_SIZEOF(nspp_planner))

/// Plan from `start` to `goal` in `view` (docs/planner.md): straight segment if free,
/// else sites, Voronoi, GVD pruning, attach, Dijkstra, Algorithm 1; then the previous path
/// (view->prev) is kept instead when it is still free from `start` and at most
/// hysteresis_px longer. On success out->p[0] == start, out->p[out->n - 1] == goal and
/// every segment keeps radius + margin from static obstacles and the boundary (grid,
/// exact) and disk radius + radius + margin from every disk (exact), except the escape:
/// a first segment leaving a disk the start is already inside moves away from its centre.
/// Typical cost on the paper's maps: see bench/bench_planner.
/// Returns NSPP_OK; NSPP_ERR_INVALID (goal or start outside the world or within
/// radius + margin of a static obstacle for the goal / inside one for the start,
/// non-finite disks); NSPP_ERR_NO_PATH (no route in this view, e.g. a higher-priority
/// robot blocks a door or sits on the goal); NSPP_ERR_CAPACITY (sites, vertices, links,
/// attach links, NSPP_MAX_PATH, NSPP_MAX_DISKS; named by nspp_planner_capacity). On any
/// error out->n = 0.
nspp_status nspp_planner_plan(nspp_planner *p, const nspp_view *view, nspp_point start, nspp_point goal,
                              nspp_path *out);

#if NSPP_PLANNER_FLOOR
/// Format version of the compiled floor (docs/scale.md#the-compiled-floor).
#define NSPP_FLOOR_BLOB_VERSION 1
/// Bytes of the floor blob's header.
#define NSPP_FLOOR_BLOB_HEADER 64

/// Write the static layer of a windowed planner (its grid's static words, its static
/// sites and their bucket index: what nspp_planner_init built with window_px > 0) as a
/// compiled floor into `buf[0 .. cap)` (little-endian, docs/scale.md#the-compiled-floor);
/// *len = the blob's size, also when it does not fit (buf NULL, cap 0: a size query).
/// Returns NSPP_OK, NSPP_ERR_CAPACITY (cap < *len; nothing written), NSPP_ERR_INVALID
/// (the planner has no window, or more static sites than graph ids hold).
nspp_status nspp_planner_floor_save(const nspp_planner *p, uint8_t *buf, size_t cap, size_t *len);

/// Make `f` a view of the static layer a windowed planner built at init (its grid's
/// static words, its static sites and their bucket index, in place: no copy), so other
/// planners of the same map and def can take it as their nspp_planner_def.floor and build
/// none of their own (docs/scale.md#shared-static-layer). `p` must outlive every planner
/// given the view and stay initialised. The same view the floor blob of `p` loads to,
/// pointing into `p`. Returns NSPP_OK, or NSPP_ERR_INVALID (the planner has no window or
/// no roadmap; f zeroed). O(1).
nspp_status nspp_planner_floor_view(const nspp_planner *p, nspp_floor *f);

/// Validate the compiled floor `buf[0 .. len)` and make `f` a view of it in place (buf
/// 4-byte aligned, outliving f, unchanged: e.g. flash). On failure f is zeroed and the
/// status says why: NSPP_ERR_INVALID (too short, bad magic, length, CRC, alignment, an
/// array out of range: a site outside the bounds, an order id >= n_sites, a bucket
/// index not rising to n_sites, a grid not the bounds' at its cell, too few words),
/// NSPP_ERR_CONFIG (another version, graph id width or NSPP_ROADMAP_BUCKETS, or a
/// big-endian host). O(len).
nspp_status nspp_floor_load(nspp_floor *f, const uint8_t *buf, size_t len);
#endif

#if NSPP_MAX_WINDOW_SITES > 0 && NSPP_AGENT_FULL_RETRY
/// Whether a windowed plan (window_px > 0) that finds no route in its window (the splice,
/// then the leg's window) falls back to the full diagram: on (true) after
/// nspp_planner_init, as documented at window_px. Off, such a plan returns
/// NSPP_ERR_NO_PATH with stats.full_skipped set; plans without a window are unchanged.
/// The agent turns it off for one plan while it waits to retry the full diagram
/// (docs/paper.md#full-diagram-retry). O(1).
void nspp_planner_full_fallback(nspp_planner *p, bool on);
#endif

#if NSPP_AGENT_STUCK_WINDOW && NSPP_ROADMAP_MAX_NODES > 0
/// Splice on (the default after init) or off: off, a long leg is planned in its own
/// window (then the full diagram, as after a splice without an exit) instead of being
/// spliced into the roadmap, until it is turned on again (the agent's stuck rule,
/// docs/paper.md#stuck-leg-window). O(1).
void nspp_planner_splice(nspp_planner *p, bool on);
#endif

/// Counts of the last plan.
const nspp_planner_stats *nspp_planner_stats_get(const nspp_planner *p);

/// The last GVD: graph nodes 0 .. stats.n_vertices-1 are the Voronoi vertices (rounded;
/// navigation points are those with nspp_planner_is_nav), links 0 .. stats.n_kept-1 are
/// GVD links, the following ones attach links; start_node / goal_node name the ends.
/// Valid until the next plan. NULL-free.
const nspp_graph *nspp_planner_gvd(const nspp_planner *p);

/// True when graph node i of the last plan is a navigation point (has a GVD link).
bool nspp_planner_is_nav(const nspp_planner *p, int i);

/// The last Dijkstra route before the shortcut: writes its length to *n and returns the
/// graph node ids (positions in nspp_planner_gvd(p)->pt).
const nspp_graph_index *nspp_planner_route(const nspp_planner *p, int *n);

/// The last capacity error of this planner: which config.h limit ran out and how much it
/// needed (NSPP_LIMIT_NONE: none since nspp_planner_init). Set by nspp_planner_init and by
/// every plan that returns NSPP_ERR_CAPACITY; a later successful plan keeps it, so a
/// fleet that reports NSPP_ERR_CAPACITY for a tick can still name it. NULL-free. Built
/// with NSPP_CAPACITY_INFO 0 (config.h; the firmware image) it stays NSPP_LIMIT_NONE.
const nspp_capacity_info *nspp_planner_capacity(const nspp_planner *p);

/// The static occupancy grid of this planner (display, tests).
const nspp_grid *nspp_planner_grid(const nspp_planner *p);

#endif /* NSPP_PLANNER_H */
