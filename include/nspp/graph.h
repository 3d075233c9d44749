/// @file graph.h
/// Geometric graph in compact adjacency form (CSR) and Dijkstra's shortest path with
/// a 1-based binary heap that keeps a back-pointer per node for O(log n) decrease-key
/// (the search step of docs/planner.md). Nodes are integer points; a link weighs the Euclidean distance
/// between its two end points (px), so no weight array is stored.
///
/// Use: nspp_graph_reset, nspp_graph_add_node / nspp_graph_add_link, nspp_graph_finish,
/// then nspp_graph_shortest_path any number of times. Fixed memory, no heap.
#ifndef NSPP_GRAPH_H
#define NSPP_GRAPH_H

#include <nspp/types.h>

/// Nodes of one graph. Default: Voronoi vertices of a full clipped diagram
/// (NSPP_VORONOI_MAX_VERTICES = 2 per site + 4) plus start and target. 24 bytes per node with 16-bit ids (point 8, offset 2, distance 4,
/// heap key 4, predecessor 2, heap slot 2, back-pointer 2), 32 with 32-bit ones.
#ifndef NSPP_GRAPH_MAX_NODES
#define NSPP_GRAPH_MAX_NODES (2 * NSPP_MAX_SITES + 6)
#endif

/// Undirected links of one graph. Default: Voronoi edges of a full diagram
/// (NSPP_VORONOI_MAX_EDGES = 3 per site + 4) plus NSPP_MAX_ATTACH attach links for each
/// of start and target. 8 bytes per link with 16-bit ids (the link list 4, both CSR
/// directions 4), 16 with 32-bit ones.
#ifndef NSPP_GRAPH_MAX_LINKS
#define NSPP_GRAPH_MAX_LINKS (3 * NSPP_MAX_SITES + 4 + 2 * NSPP_MAX_ATTACH)
#endif

NSPP_STATIC_ASSERT(NSPP_GRAPH_MAX_NODES >= 2 && NSPP_GRAPH_MAX_LINKS >= 1, "a graph holds 2 nodes and a link");

/// Node id and CSR offset type: 16 bit while NSPP_GRAPH_MAX_NODES < 65535 and
/// 2 * NSPP_GRAPH_MAX_LINKS < 65535 (the paper's maps, the firmware), else 32 bit (large
/// floors: NSPP_MAX_SITES above about 10 900). The top value is NSPP_GRAPH_NONE.
#if NSPP_GRAPH_MAX_NODES < 65535 && 2L * NSPP_GRAPH_MAX_LINKS < 65535L
typedef uint16_t nspp_graph_index;
#define NSPP_GRAPH_NONE 0xFFFFu
#else
typedef uint32_t nspp_graph_index;
#define NSPP_GRAPH_NONE 0xFFFFFFFFu
#endif
NSPP_STATIC_ASSERT(2L * NSPP_GRAPH_MAX_LINKS < 2147483647L, "CSR offsets fit 31 bits");

/// The graph plus its Dijkstra workspace. Caller-owned; about
/// 24 * NSPP_GRAPH_MAX_NODES + 8 * NSPP_GRAPH_MAX_LINKS bytes (see sizeof).
typedef struct nspp_graph {
    int n_nodes;       ///< nodes added
    int n_links;       ///< links added
    bool built;        ///< nspp_graph_finish done since the last change
    nspp_point pt[NSPP_GRAPH_MAX_NODES];       ///< node positions, px
    nspp_graph_index link[NSPP_GRAPH_MAX_LINKS][2];    ///< link list (u, v)
    nspp_graph_index off[NSPP_GRAPH_MAX_NODES + 1];    ///< CSR: neighbours of u are adj[off[u] .. off[u+1])
    nspp_graph_index adj[2 * NSPP_GRAPH_MAX_LINKS];    ///< CSR neighbour ids
    float dist[NSPP_GRAPH_MAX_NODES];          ///< Dijkstra: distance from the source, px
    float key[NSPP_GRAPH_MAX_NODES];           ///< heap key: distance (+ guide in the any-angle search), px
    nspp_graph_index prev[NSPP_GRAPH_MAX_NODES];       ///< Dijkstra: predecessor or NSPP_GRAPH_NONE
    nspp_graph_index heap[NSPP_GRAPH_MAX_NODES + 1];   ///< 1-based binary min-heap of node ids
    nspp_graph_index slot[NSPP_GRAPH_MAX_NODES];       ///< back-pointer: heap index, 0 = never queued, NSPP_GRAPH_NONE = settled
    int settled;                               ///< nodes settled by the last search (for benches)
} nspp_graph;

/// Empty the graph (O(1)).
void nspp_graph_reset(nspp_graph *g);

/// Append a node at `p` (px); its id is the previous node count.
/// Returns NSPP_ERR_CAPACITY when NSPP_GRAPH_MAX_NODES nodes exist (graph unchanged).
nspp_status nspp_graph_add_node(nspp_graph *g, nspp_point p);

/// Append the undirected link u-v, weighted by the distance between the node points.
/// Self-links and duplicate links are allowed (harmless to Dijkstra).
/// Returns NSPP_ERR_INVALID when u or v is not a node id, NSPP_ERR_CAPACITY when
/// NSPP_GRAPH_MAX_LINKS links exist (graph unchanged).
nspp_status nspp_graph_add_link(nspp_graph *g, int u, int v);

/// Build the CSR adjacency from the link list. Neighbours of a node are stored in the
/// order their links were added, which fixes Dijkstra's tie-breaking. O(nodes + links).
void nspp_graph_finish(nspp_graph *g);

/// Shortest route src -> dst by Dijkstra (binary heap, decrease-key). Ties: the heap
/// orders by (distance, node id), and a node's predecessor changes only on a strictly
/// shorter distance, so equal-cost routes always resolve the same way.
/// Writes the node ids src ... dst to `route` (at most `max_route`), their count to
/// `*n_route` and the length (px) to `*len_px` (either may be NULL). Stops as soon as
/// dst is settled. O((nodes + links) log nodes). Calls nspp_graph_finish if needed.
/// Returns NSPP_OK, NSPP_ERR_INVALID (src or dst not a node), NSPP_ERR_NO_PATH (dst not
/// reachable; *n_route = 0), NSPP_ERR_CAPACITY (route longer than max_route; *n_route = 0).
nspp_status nspp_graph_shortest_path(nspp_graph *g, int src, int dst, nspp_graph_index *route, int max_route,
                                     int *n_route, float *len_px);

/// Line-of-sight predicate for nspp_graph_shortest_path_any_angle: true when the straight
/// segment between the two node points is free. Called with `a` the earlier point.
typedef bool (*nspp_graph_sight_fn)(void *ctx, nspp_point a, nspp_point b);

/// Same search with any-angle relaxation (lazy Theta*-style, guided A*-like by the
/// straight distance to dst, so fewer nodes are settled than by plain Dijkstra): a
/// settled node u offers its neighbours v its own predecessor w as theirs (cost
/// dist[w] + |w v|) on trust; when v is settled, the sight w -> v is checked once, and
/// if it fails v falls back to its best settled graph neighbour. The route is then a
/// chain of visible jumps (not necessarily graph links) whose length tracks the
/// shortened path, so the choice between ways round an obstacle follows the length the
/// robot will drive, not the zig-zag of the graph. At most one sight test per settled
/// node. Lengths are approximate (a fallback can lengthen a settled node). Same ties,
/// statuses and outputs as nspp_graph_shortest_path.
nspp_status nspp_graph_shortest_path_any_angle(nspp_graph *g, int src, int dst, nspp_graph_sight_fn sight, void *ctx,
                                               nspp_graph_index *route, int max_route, int *n_route, float *len_px);

/// Shortest route from `src` to the best of the exit nodes first_exit .. first_exit +
/// n_exits - 1, each with a terminal cost exit_cost[k] >= 0 (px; e.g. a cost-to-go
/// beyond the graph, roadmap.h): the exit minimising the route length plus its terminal
/// cost. Plain Dijkstra (same heap and ties as nspp_graph_shortest_path), stopped once
/// no unsettled node can beat the best exit. Writes the route src ... exit to `route`,
/// its count to *n_route and the total (length + terminal cost) to *len_px (either may
/// be NULL). Returns NSPP_OK, NSPP_ERR_INVALID (src or the exit range not nodes),
/// NSPP_ERR_NO_PATH (no exit reachable), NSPP_ERR_CAPACITY (route longer than max_route).
nspp_status nspp_graph_shortest_path_exits(nspp_graph *g, int src, int first_exit, int n_exits, const float *exit_cost,
                                           nspp_graph_index *route, int max_route, int *n_route, float *len_px);

/// Degree of node u after nspp_graph_finish (0 for ids out of range).
int nspp_graph_degree(const nspp_graph *g, int u);

#endif /* NSPP_GRAPH_H */
