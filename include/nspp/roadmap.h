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
/* Roadmap ids and CSR offsets are graph ids (nspp_graph_index), but the roadmap may be
 * larger than one plan's graph: a window-sized graph with a floor-sized compiled roadmap
 * (docs/firmware.md#a-real-floor). */
NSPP_STATIC_ASSERT((unsigned long)NSPP_ROADMAP_MAX_NODES < (unsigned long)NSPP_GRAPH_NONE, "roadmap ids are graph ids");
NSPP_STATIC_ASSERT(2UL * NSPP_ROADMAP_MAX_LINKS < (unsigned long)NSPP_GRAPH_NONE, "roadmap offsets are graph offsets");

#if NSPP_ROADMAP_MAX_NODES > 0
/// The static roadmap, a read-only view: node i at pt[i] (integer, px), neighbours
/// adj[off[i] .. off[i+1]). Its arrays live in an nspp_roadmap_store (nspp_roadmap_build)
/// or, used in place, in a compiled blob (nspp_roadmap_load: a const pointer into flash,
/// no copy; docs/scale.md#the-compiled-roadmap). Links keep radius + margin from every
/// static obstacle and the boundary (the GVD's free-space test with no disks).
typedef struct nspp_roadmap {
    int n_nodes;
    int n_links;
    float clear_px;    ///< radius + margin it was built for, px
    nspp_rect bounds;  ///< the map's bounds
    int32_t bucket_w, bucket_h; ///< bucket size, px: the bounds in NSPP_ROADMAP_BUCKETS^2 buckets
    /* The configuration it was built for (set by the planner; checked when a planner is
     * given a loaded roadmap, nspp_planner_def.roadmap). */
    float radius_px, margin_px; ///< the planner's radius and margin
    int32_t cell_px;            ///< the planner's grid cell
    uint32_t map_key;           ///< nspp_roadmap_map_key of the map and site spacings
    /// Nodes are numbered bucket by bucket (row-major): bucket k holds bucket[k] .. bucket[k+1]-1.
    const nspp_graph_index *bucket; ///< NSPP_ROADMAP_BUCKETS^2 + 1 entries
    const nspp_point *pt;           ///< n_nodes entries
    const nspp_graph_index *off;    ///< n_nodes + 1 entries
    const nspp_graph_index *adj;    ///< 2 * n_links entries
} nspp_roadmap;

/// The storage of a roadmap built on this machine (the planner's own when
/// NSPP_ROADMAP_BUILD is 1; its size is the RAM a roadmap loaded from flash saves).
typedef struct nspp_roadmap_store {
    nspp_graph_index bucket[NSPP_ROADMAP_BUCKETS * NSPP_ROADMAP_BUCKETS + 1];
    nspp_point pt[NSPP_ROADMAP_MAX_NODES];
    nspp_graph_index off[NSPP_ROADMAP_MAX_NODES + 1];
    nspp_graph_index adj[2 * NSPP_ROADMAP_MAX_LINKS];
} nspp_roadmap_store;

/// Cost-to-go over one roadmap to one goal: cost[i] is the length (px) of the roadmap
/// route from node i to the goal (INFINITY: none), next[i] the next node on it
/// (NSPP_GRAPH_NONE: straight to the goal). Caller-owned; one per robot (its goal):
/// 4 + sizeof(nspp_graph_index) bytes per node, 6 with 16-bit ids. The search's heap is
/// a workspace the caller lends nspp_roadmap_goal_set (the planner: its idle Voronoi
/// scratch), not kept here.
typedef struct nspp_roadmap_goal {
    bool valid;          ///< set by nspp_roadmap_goal_set
    nspp_point goal;     ///< the goal it was computed for
    int n_attach;        ///< roadmap nodes linked straight to the goal
    int settled;         ///< nodes settled (benches)
    float cost[NSPP_ROADMAP_MAX_NODES];
    nspp_graph_index next[NSPP_ROADMAP_MAX_NODES];
    nspp_graph_index *heap; ///< during nspp_roadmap_goal_set: 1-based binary heap (in its `work`)
    nspp_graph_index *slot; ///< during nspp_roadmap_goal_set: heap back-pointers (in its `work`)
} nspp_roadmap_goal;

/// Graph ids of the workspace nspp_roadmap_goal_set needs for a roadmap of n nodes.
#define NSPP_ROADMAP_GOAL_WORK(n) (2 * (n) + 1)

/// Build the roadmap of the static layer: the Voronoi diagram of `sites[0 .. n)` over the
/// map's bounds (in `vd`), its edges kept by nspp_gvd_build in the space of `map` and
/// `grid` with no disks (in `g`, with the bitsets `nav` and `scratch` of
/// NSPP_GVD_BITSET_WORDS words), then the navigation points and links copied to `store`,
/// which `rm` then views (its configuration fields zero: the planner sets them).
/// `vd`, `g`, `nav` and `scratch` are workspaces (the planner's own). O(n log n + edges *
/// cells). Returns NSPP_OK, NSPP_ERR_CAPACITY (*needed_nodes or *needed_links set to
/// the count needed, the other 0: more than NSPP_ROADMAP_MAX_NODES / _LINKS, or the
/// workspaces' own capacities), or the Voronoi build's status.
nspp_status nspp_roadmap_build(nspp_roadmap *rm, nspp_roadmap_store *store, const nspp_map *map, const nspp_grid *grid, float clear_px,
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
/// goal; cg->valid stays false). `work`: NSPP_ROADMAP_GOAL_WORK(rm->n_nodes) graph ids of
/// scratch, used during the call only (cg->heap and cg->slot point into it).
nspp_status nspp_roadmap_goal_set(const nspp_roadmap *rm, nspp_roadmap_goal *cg, nspp_gvd_space *space,
                                  nspp_point goal, float radius_px, nspp_graph_index *work);

/// Format version of the compiled roadmap (docs/scale.md#the-compiled-roadmap).
#define NSPP_ROADMAP_BLOB_VERSION 1
/// Bytes of the blob's header (the payload starts here, 8-byte aligned).
#define NSPP_ROADMAP_BLOB_HEADER 72

/// Fingerprint of what a roadmap depends on besides radius, margin and cell: the map's
/// shape, bounds and every obstacle vertex, and the resolved site spacings (px).
/// CRC-32 (IEEE 802.3, reflected, polynomial 0xEDB88320) of their little-endian bytes.
uint32_t nspp_roadmap_map_key(const nspp_map *map, float edge_spacing_px, float boundary_spacing_px);

/// CRC-32 (IEEE 802.3: reflected, polynomial 0xEDB88320, initial and final 0xFFFFFFFF;
/// "123456789" -> 0xCBF43926) of `len` bytes.
uint32_t nspp_roadmap_crc32(const uint8_t *buf, size_t len);

/// Bytes of the blob of `rm` (header, arrays, CRC).
size_t nspp_roadmap_blob_size(const nspp_roadmap *rm);

/// Write `rm` as a compiled roadmap into `buf[0 .. cap)` (little-endian, the format of
/// docs/scale.md#the-compiled-roadmap); *len = the blob's size, also when it does not
/// fit (a size query: buf may be NULL with cap 0). Returns NSPP_OK, NSPP_ERR_CAPACITY
/// (cap < *len; nothing written) or NSPP_ERR_INVALID (`rm` views no arrays: a planner
/// without a window has no roadmap).
nspp_status nspp_roadmap_save(const nspp_roadmap *rm, uint8_t *buf, size_t cap, size_t *len);

/// Validate the compiled roadmap `buf[0 .. len)` and make `rm` a view of it in place
/// (its arrays point into buf: buf must outlive rm and stay unchanged, e.g. flash).
/// Every field is checked; on any failure rm is zeroed (n_nodes 0) and the status says
/// why: NSPP_ERR_INVALID (too short, bad magic, length not the header's, CRC mismatch,
/// buf not 4-byte aligned, an array out of range: a bucket or CSR offset not rising to
/// its total, a neighbour id >= n_nodes, a node outside the bounds or not in its
/// bucket), NSPP_ERR_CONFIG (another format version, graph id width or
/// NSPP_ROADMAP_BUCKETS, or a big-endian host), NSPP_ERR_CAPACITY (more nodes or links
/// than NSPP_ROADMAP_MAX_NODES / _LINKS). O(len); reads only buf[0 .. len).
nspp_status nspp_roadmap_load(nspp_roadmap *rm, const uint8_t *buf, size_t len);
#endif

#endif /* NSPP_ROADMAP_H */
