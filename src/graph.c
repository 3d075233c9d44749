#include <math.h>

#include <nspp/graph.h>

/* Back-pointer value of a node whose distance is final. */
#define SLOT_SETTLED NSPP_GRAPH_NONE

void nspp_graph_reset(nspp_graph *g)
{
    NSPP_ASSERT(g != NULL);
    g->n_nodes = 0;
    g->n_links = 0;
    g->built = false;
    g->settled = 0;
}

nspp_status nspp_graph_add_node(nspp_graph *g, nspp_point p)
{
    NSPP_ASSERT(g != NULL);
    if (g->n_nodes >= NSPP_GRAPH_MAX_NODES)
        return NSPP_ERR_CAPACITY;
    g->pt[g->n_nodes++] = p;
    g->built = false;
    return NSPP_OK;
}

nspp_status nspp_graph_add_link(nspp_graph *g, int u, int v)
{
    NSPP_ASSERT(g != NULL);
    if (u < 0 || v < 0 || u >= g->n_nodes || v >= g->n_nodes)
        return NSPP_ERR_INVALID;
    if (g->n_links >= NSPP_GRAPH_MAX_LINKS)
        return NSPP_ERR_CAPACITY;
    g->link[g->n_links][0] = (nspp_graph_index)u;
    g->link[g->n_links][1] = (nspp_graph_index)v;
    g->n_links++;
    g->built = false;
    return NSPP_OK;
}

void nspp_graph_finish(nspp_graph *g)
{
    NSPP_ASSERT(g != NULL);
    const int n = g->n_nodes;
    /* Count degrees into off[u + 1], prefix-sum, then fill with a moving cursor
     * kept in off[u] (shifted back at the end). */
    for (int u = 0; u <= n; u++)
        g->off[u] = 0;
    for (int e = 0; e < g->n_links; e++) {
        g->off[g->link[e][0] + 1]++;
        g->off[g->link[e][1] + 1]++;
    }
    for (int u = 0; u < n; u++)
        g->off[u + 1] = (nspp_graph_index)(g->off[u + 1] + g->off[u]);
    for (int e = 0; e < g->n_links; e++) {
        const nspp_graph_index a = g->link[e][0], b = g->link[e][1];
        g->adj[g->off[a]++] = b;
        g->adj[g->off[b]++] = a;
    }
    for (int u = n; u > 0; u--)
        g->off[u] = g->off[u - 1];
    g->off[0] = 0;
    g->built = true;
}

int nspp_graph_degree(const nspp_graph *g, int u)
{
    NSPP_ASSERT(g != NULL);
    if (!g->built || u < 0 || u >= g->n_nodes)
        return 0;
    return (int)g->off[u + 1] - (int)g->off[u];
}

static float link_len(const nspp_graph *g, int u, int v)
{
    const float dx = (float)(g->pt[u].x - g->pt[v].x);
    const float dy = (float)(g->pt[u].y - g->pt[v].y);
    return sqrtf(dx * dx + dy * dy);
}

static bool adjacent(const nspp_graph *g, nspp_graph_index u, nspp_graph_index v)
{
    for (int k = (int)g->off[u]; k < (int)g->off[u + 1]; k++)
        if (g->adj[k] == v)
            return true;
    return false;
}

/* Heap order: smaller key (distance, plus the straight distance to the target in the
 * any-angle search) first, then smaller node id (fixed tie rule). */
static bool heap_less(const nspp_graph *g, nspp_graph_index a, nspp_graph_index b)
{
    if (g->key[a] != g->key[b])
        return g->key[a] < g->key[b];
    return a < b;
}

static void heap_place(nspp_graph *g, int i, nspp_graph_index u)
{
    g->heap[i] = u;
    g->slot[u] = (nspp_graph_index)i;
}

/* Move heap[i] towards the root while it beats its parent (insert, decrease-key). */
static void heap_up(nspp_graph *g, int i)
{
    const nspp_graph_index u = g->heap[i];
    while (i > 1 && heap_less(g, u, g->heap[i / 2])) {
        heap_place(g, i, g->heap[i / 2]);
        i /= 2;
    }
    heap_place(g, i, u);
}

static void heap_down(nspp_graph *g, int i, int count)
{
    const nspp_graph_index u = g->heap[i];
    for (;;) {
        int c = 2 * i;
        if (c > count)
            break;
        if (c + 1 <= count && heap_less(g, g->heap[c + 1], g->heap[c]))
            c++;
        if (!heap_less(g, g->heap[c], u))
            break;
        heap_place(g, i, g->heap[c]);
        i = c;
    }
    heap_place(g, i, u);
}

/* Every node unreached, src queued at key src_key; the queue's length (1). (search()
 * writes this out itself: a call there costs 12 B of firmware flash.) */
static int search_start(nspp_graph *g, int src, float src_key)
{
    if (!g->built)
        nspp_graph_finish(g);
    const int n = g->n_nodes;
    for (int u = 0; u < n; u++) {
        g->dist[u] = INFINITY;
        g->prev[u] = NSPP_GRAPH_NONE;
        g->slot[u] = 0;
    }
    g->settled = 0;
    g->dist[src] = 0.0f;
    g->key[src] = src_key;
    heap_place(g, 1, (nspp_graph_index)src);
    return 1;
}

/* v's key went down: queue it (a node enters the heap at most once, so the length stays
 * <= n) or move it up through its back-pointer (decrease-key). The new length. */
static int heap_offer(nspp_graph *g, nspp_graph_index v, int count)
{
    if (g->slot[v] == 0) {
        heap_place(g, ++count, v);
        heap_up(g, count);
    } else {
        heap_up(g, (int)g->slot[v]);
    }
    return count;
}

/* The route src ... dst along the predecessors into route[], NSPP_ERR_CAPACITY when it
 * does not fit max_route; len is its length in px. */
static nspp_status route_out(const nspp_graph *g, int dst, float len, nspp_graph_index *route, int max_route,
                             int *n_route, float *len_px)
{
    int n = 0;
    for (nspp_graph_index u = (nspp_graph_index)dst; u != NSPP_GRAPH_NONE; u = g->prev[u])
        n++;
    if (n > max_route)
        return NSPP_ERR_CAPACITY;
    int i = n;
    for (nspp_graph_index u = (nspp_graph_index)dst; u != NSPP_GRAPH_NONE; u = g->prev[u])
        route[--i] = u;
    if (n_route != NULL)
        *n_route = n;
    if (len_px != NULL)
        *len_px = len;
    return NSPP_OK;
}

static nspp_status search(nspp_graph *g, int src, int dst, nspp_graph_sight_fn sight, void *ctx, nspp_graph_index *route,
                          int max_route, int *n_route, float *len_px)
{
    NSPP_ASSERT(g != NULL);
    NSPP_ASSERT(route != NULL || max_route == 0);
    if (n_route != NULL)
        *n_route = 0;
    if (src < 0 || dst < 0 || src >= g->n_nodes || dst >= g->n_nodes)
        return NSPP_ERR_INVALID;
    /* A*-style guide for the any-angle search only: the straight distance to dst is a
     * consistent lower bound, so fewer nodes are settled. Plain search: Dijkstra. */
    const bool guided = sight != NULL;
    if (!g->built)
        nspp_graph_finish(g);
    for (int u = 0; u < g->n_nodes; u++) {
        g->dist[u] = INFINITY;
        g->prev[u] = NSPP_GRAPH_NONE;
        g->slot[u] = 0;
    }
    int count = 0;
    g->settled = 0;
    g->dist[src] = 0.0f;
    g->key[src] = guided ? link_len(g, src, dst) : 0.0f;
    heap_place(g, ++count, (nspp_graph_index)src);

    bool found = false;
    while (count > 0) {
        const nspp_graph_index u = g->heap[1];
        g->slot[u] = SLOT_SETTLED;
        g->settled++;
        if (--count > 0) {
            g->heap[1] = g->heap[count + 1];
            heap_down(g, 1, count);
        }
        /* Any-angle (lazy): u was reached straight from its predecessor's predecessor
         * on trust; check that sight now, once per settled node. A predecessor that is
         * a graph neighbour needs no test (links are free). Without sight, fall back to
         * the best settled neighbour (the one that relaxed u is one). */
        if (sight != NULL && g->prev[u] != NSPP_GRAPH_NONE && !adjacent(g, u, g->prev[u]) &&
            !sight(ctx, g->pt[g->prev[u]], g->pt[u])) {
            float best = INFINITY;
            nspp_graph_index from = NSPP_GRAPH_NONE;
            for (int k = (int)g->off[u]; k < (int)g->off[u + 1]; k++) {
                const nspp_graph_index nb = g->adj[k];
                if (g->slot[nb] != SLOT_SETTLED || nb == u)
                    continue;
                const float d = g->dist[nb] + link_len(g, (int)nb, (int)u);
                if (d < best) {
                    best = d;
                    from = nb;
                }
            }
            g->dist[u] = best;
            g->prev[u] = from;
        }
        if (u == (nspp_graph_index)dst) {
            found = true;
            break;
        }
        /* Any-angle: offer u's neighbours u's own predecessor as theirs. */
        const nspp_graph_index w = sight != NULL ? g->prev[u] : NSPP_GRAPH_NONE;
        for (int k = (int)g->off[u]; k < (int)g->off[u + 1]; k++) {
            const nspp_graph_index v = g->adj[k];
            if (g->slot[v] == SLOT_SETTLED)
                continue;
            nspp_graph_index from = u;
            float d = g->dist[u] + link_len(g, (int)u, (int)v);
            if (w != NSPP_GRAPH_NONE) {
                const float dw = g->dist[w] + link_len(g, (int)w, (int)v);
                if (dw < d) {
                    from = w;
                    d = dw;
                }
            }
            /* Strictly shorter only: the first predecessor found keeps a tie. */
            if (!(d < g->dist[v]))
                continue;
            g->dist[v] = d;
            g->prev[v] = from;
            g->key[v] = guided ? d + link_len(g, (int)v, dst) : d;
            count = heap_offer(g, v, count);
        }
    }
    if (!found)
        return NSPP_ERR_NO_PATH;
    return route_out(g, dst, g->dist[dst], route, max_route, n_route, len_px);
}

nspp_status nspp_graph_shortest_path(nspp_graph *g, int src, int dst, nspp_graph_index *route, int max_route,
                                     int *n_route, float *len_px)
{
    return search(g, src, dst, NULL, NULL, route, max_route, n_route, len_px);
}

nspp_status nspp_graph_shortest_path_any_angle(nspp_graph *g, int src, int dst, nspp_graph_sight_fn sight, void *ctx,
                                               nspp_graph_index *route, int max_route, int *n_route, float *len_px)
{
    NSPP_ASSERT(sight != NULL);
    return search(g, src, dst, sight, ctx, route, max_route, n_route, len_px);
}

nspp_status nspp_graph_shortest_path_exits(nspp_graph *g, int src, int first_exit, int n_exits, const float *exit_cost,
                                           nspp_graph_index *route, int max_route, int *n_route, float *len_px)
{
    NSPP_ASSERT(g != NULL && (exit_cost != NULL || n_exits == 0));
    NSPP_ASSERT(route != NULL || max_route == 0);
    if (n_route != NULL)
        *n_route = 0;
    if (src < 0 || src >= g->n_nodes || n_exits < 0 || first_exit < 0 || first_exit + n_exits > g->n_nodes)
        return NSPP_ERR_INVALID;
    int count = search_start(g, src, 0.0f);
    float best = INFINITY;
    int best_exit = -1;
    while (count > 0) {
        const nspp_graph_index u = g->heap[1];
        /* Terminal costs are >= 0: nothing settled later beats the best exit. */
        if (!(g->dist[u] < best))
            break;
        g->slot[u] = SLOT_SETTLED;
        g->settled++;
        if (--count > 0) {
            g->heap[1] = g->heap[count + 1];
            heap_down(g, 1, count);
        }
        const int k = (int)u - first_exit;
        if (k >= 0 && k < n_exits && g->dist[u] + exit_cost[k] < best) {
            best = g->dist[u] + exit_cost[k];
            best_exit = (int)u;
        }
        for (int e = (int)g->off[u]; e < (int)g->off[u + 1]; e++) {
            const nspp_graph_index v = g->adj[e];
            if (g->slot[v] == SLOT_SETTLED)
                continue;
            const float d = g->dist[u] + link_len(g, (int)u, (int)v);
            if (!(d < g->dist[v])) /* strictly shorter only: fixed ties */
                continue;
            g->dist[v] = d;
            g->prev[v] = u;
            g->key[v] = d;
            count = heap_offer(g, v, count);
        }
    }
    if (best_exit < 0)
        return NSPP_ERR_NO_PATH;
    return route_out(g, best_exit, best, route, max_route, n_route, len_px);
}
