/// @file roadmap.h (docs/paper.md#static-roadmap)
/// The static roadmap of a floor (docs/scale.md#the-static-roadmap): the navigation points
/// and links of the GVD of the static layer alone (static sites, static obstacles and the
/// boundary, no disks), built once per robot radius, and a cost-to-go over it to one
/// leg goal (Dijkstra once per goal). The planner splices a long leg's plan from the
/// local GVD inside a window around the robot and this roadmap outside it.
///
/// Below the planner: uses voronoi, gvd and graph only. Caller-owned fixed memory.
#ifndef NSPP_ROADMAP_H
#define NSPP_ROADMAP_H

#include <nspp/types.h>
#include <nspp/map.h>
#include <nspp/grid.h>
#include <nspp/graph.h>
#include <nspp/gvd.h>
#include <nspp/voronoi.h>

/* Capacities NSPP_ROADMAP_MAX_NODES, NSPP_ROADMAP_MAX_LINKS, NSPP_ROADMAP_EXITS: config.h. */
NSPP_STATIC_ASSERT(NSPP_ROADMAP_MAX_NODES <= NSPP_GRAPH_MAX_NODES, "roadmap ids are graph ids");
NSPP_STATIC_ASSERT(2L * NSPP_ROADMAP_MAX_LINKS <= 2L * NSPP_GRAPH_MAX_LINKS, "roadmap offsets are graph offsets");

#if NSPP_ROADMAP_MAX_NODES > 0
/// The static roadmap: node i at pt[i] (integer, px), neighbours adj[off[i] .. off[i+1]).
/// Read-only after nspp_roadmap_build. Links keep radius + margin from every static
/// obstacle and the boundary (the GVD's free-space test with no disks).
typedef struct nspp_roadmap {
    int n_nodes;
    int n_links;
    float clear_px;    ///< radius + margin it was built for, px
    nspp_rect bounds;  ///< the map's bounds
    int32_t bucket_w, bucket_h; ///< bucket size, px: the bounds in NSPP_ROADMAP_BUCKETS^2 buckets
    /// Nodes are numbered bucket by bucket (row-major): bucket k holds bucket[k] .. bucket[k+1]-1.
    nspp_graph_index bucket[NSPP_ROADMAP_BUCKETS * NSPP_ROADMAP_BUCKETS + 1];
    nspp_point pt[NSPP_ROADMAP_MAX_NODES];
    nspp_graph_index off[NSPP_ROADMAP_MAX_NODES + 1];
    nspp_graph_index adj[2 * NSPP_ROADMAP_MAX_LINKS];
} nspp_roadmap;

/// Cost-to-go over one roadmap to one goal: cost[i] is the length (px) of the roadmap
/// route from node i to the goal (INFINITY: none), next[i] the next node on it
/// (NSPP_GRAPH_NONE: straight to the goal). Caller-owned; one per robot (its goal).
typedef struct nspp_roadmap_goal {
    bool valid;          ///< set by nspp_roadmap_goal_set
    nspp_point goal;     ///< the goal it was computed for
    int n_attach;        ///< roadmap nodes linked straight to the goal
    int settled;         ///< nodes settled (benches)
    float cost[NSPP_ROADMAP_MAX_NODES];
    nspp_graph_index next[NSPP_ROADMAP_MAX_NODES];
    nspp_graph_index heap[NSPP_ROADMAP_MAX_NODES + 1]; ///< 1-based binary heap (workspace)
    nspp_graph_index slot[NSPP_ROADMAP_MAX_NODES];     ///< heap back-pointers (workspace)
} nspp_roadmap_goal;

/// Build the roadmap of the static layer: the Voronoi diagram of `sites[0 .. n)` over the
/// map's bounds (in `vd`), its edges kept by nspp_gvd_build in the space of `map` and
/// `grid` with no disks (in `g`, with the bitsets `nav` and `scratch` of
/// NSPP_GVD_BITSET_WORDS words), then the navigation points and links copied to `rm`.
/// `vd`, `g`, `nav` and `scratch` are workspaces (the planner's own). O(n log n + edges *
/// cells). Returns NSPP_OK, NSPP_ERR_CAPACITY (*needed_nodes or *needed_links set to
/// the count needed, the other 0: more than NSPP_ROADMAP_MAX_NODES / _LINKS, or the
/// workspaces' own capacities), or the Voronoi build's status.
nspp_status nspp_roadmap_build(nspp_roadmap *rm, const nspp_map *map, const nspp_grid *grid, float clear_px,
                               const nspp_point *sites, int n, nspp_voronoi *vd, nspp_graph *g, uint32_t *nav,
                               uint32_t *scratch, int32_t *needed_nodes, int32_t *needed_links);

/// The bucket of point q (clamped to the bounds' buckets): row-major, 0 ..
/// NSPP_ROADMAP_BUCKETS^2 - 1.
int nspp_roadmap_bucket(const nspp_roadmap *rm, nspp_point q);

/// Cost-to-go to `goal` over `rm` (Dijkstra from the goal, any-angle: next[] are straight jumps, see roadmap.c): the goal is linked to the
/// roadmap nodes within `radius_px` whose segment node -> goal is free in `space` (its
/// disks are not used: pass a space without disks; its goal should be `goal` for the
/// slack rule), the radius doubled until one is found or it spans the map. O(nodes log
/// nodes + attach tests). Returns NSPP_OK or NSPP_ERR_NO_PATH (no roadmap node sees the
/// goal; cg->valid stays false).
nspp_status nspp_roadmap_goal_set(const nspp_roadmap *rm, nspp_roadmap_goal *cg, nspp_gvd_space *space,
                                  nspp_point goal, float radius_px);
#endif

#endif /* NSPP_ROADMAP_H */
