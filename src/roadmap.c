#include <math.h>

#include <nspp/roadmap.h>

#if NSPP_ROADMAP_MAX_NODES > 0

nspp_status nspp_roadmap_build(nspp_roadmap *rm, const nspp_map *map, const nspp_grid *grid, float clear_px,
                               const nspp_point *sites, int n, nspp_voronoi *vd, nspp_graph *g, uint32_t *nav,
                               uint32_t *scratch, int32_t *needed_nodes, int32_t *needed_links)
{
    NSPP_ASSERT(rm != NULL && map != NULL && grid != NULL && vd != NULL && g != NULL && nav != NULL &&
                scratch != NULL && needed_nodes != NULL && needed_links != NULL);
    rm->n_nodes = 0;
    rm->n_links = 0;
    rm->clear_px = clear_px;
    rm->bounds = map->bounds;
    rm->off[0] = 0;
    *needed_nodes = *needed_links = 0;
    nspp_status st = nspp_voronoi_build(vd, sites, n, map->bounds);
    if (st != NSPP_OK)
        return st;
#if NSPP_VORONOI_CELLS
    const nspp_vor_index *cell_start = vd->cell_start, *cell_edges = NSPP_VORONOI_CELL_EDGES(vd);
#else
    const nspp_vor_index *cell_start = NULL, *cell_edges = NULL;
#endif
    const nspp_diagram dg = {vd->n_vertices, vd->n_edges, vd->vertices, vd->edges, cell_start, cell_edges};
    /* The static layer's free space: no disks; start and goal outside the bounds, so no
     * vertex takes the endpoint rules. */
    const nspp_point away = {map->bounds.x0 - 1000, map->bounds.y0 - 1000};
    nspp_gvd_space space;
    nspp_gvd_space_init(&space, map, grid, NULL, 0, clear_px, away, away);
    int kept = 0;
    st = nspp_gvd_build(g, &space, &dg, nav, scratch, &kept);
    if (st == NSPP_ERR_CAPACITY) {
        if (vd->n_vertices > NSPP_GRAPH_MAX_NODES - 2)
            *needed_nodes = vd->n_vertices;
        else
            *needed_links = kept + 1;
    }
    if (st != NSPP_OK)
        return st;
    /* Navigation points (vertices with a kept link) get roadmap ids in vertex order;
     * g->dist holds the map from vertex to roadmap id while copying. */
    int m = 0;
    for (int i = 0; i < g->n_nodes; i++)
        if ((nav[i >> 5] >> (i & 31)) & 1u)
            m++;
    if (m > NSPP_ROADMAP_MAX_NODES) {
        *needed_nodes = m;
        return NSPP_ERR_CAPACITY;
    }
    if (kept > NSPP_ROADMAP_MAX_LINKS) {
        *needed_links = kept;
        return NSPP_ERR_CAPACITY;
    }
    /* Roadmap ids in bucket order (a counting sort, stable in vertex order), so the nodes
     * of a window are found in its buckets: rm->bucket[b] .. rm->bucket[b + 1]. */
    rm->bucket_w = (map->bounds.x1 - map->bounds.x0) / NSPP_ROADMAP_BUCKETS + 1;
    rm->bucket_h = (map->bounds.y1 - map->bounds.y0) / NSPP_ROADMAP_BUCKETS + 1;
    for (int k = 0; k <= NSPP_ROADMAP_BUCKETS * NSPP_ROADMAP_BUCKETS; k++)
        rm->bucket[k] = 0;
    for (int i = 0; i < g->n_nodes; i++)
        if ((nav[i >> 5] >> (i & 31)) & 1u)
            rm->bucket[nspp_roadmap_bucket(rm, g->pt[i]) + 1]++;
    for (int k = 0; k < NSPP_ROADMAP_BUCKETS * NSPP_ROADMAP_BUCKETS; k++)
        rm->bucket[k + 1] = (nspp_graph_index)(rm->bucket[k + 1] + rm->bucket[k]);
    nspp_graph_index *const id = g->prev; /* vertex -> roadmap id (workspace) */
    for (int i = 0; i < g->n_nodes; i++) {
        id[i] = NSPP_GRAPH_NONE;
        if ((nav[i >> 5] >> (i & 31)) & 1u) {
            const int k = nspp_roadmap_bucket(rm, g->pt[i]);
            id[i] = rm->bucket[k]++;
            rm->pt[id[i]] = g->pt[i];
        }
    }
    for (int k = NSPP_ROADMAP_BUCKETS * NSPP_ROADMAP_BUCKETS; k > 0; k--)
        rm->bucket[k] = rm->bucket[k - 1];
    rm->bucket[0] = 0;
    /* CSR over the kept links, both directions, in link order (fixed ties). */
    for (int u = 0; u <= m; u++)
        rm->off[u] = 0;
    for (int e = 0; e < kept; e++) {
        rm->off[id[g->link[e][0]] + 1]++;
        rm->off[id[g->link[e][1]] + 1]++;
    }
    for (int u = 0; u < m; u++)
        rm->off[u + 1] = (nspp_graph_index)(rm->off[u + 1] + rm->off[u]);
    for (int e = 0; e < kept; e++) {
        const nspp_graph_index a = id[g->link[e][0]], b = id[g->link[e][1]];
        rm->adj[rm->off[a]++] = b;
        rm->adj[rm->off[b]++] = a;
    }
    for (int u = m; u > 0; u--)
        rm->off[u] = rm->off[u - 1];
    rm->off[0] = 0;
    rm->n_nodes = m;
    rm->n_links = kept;
    return NSPP_OK;
}

static float dist_pt(nspp_point a, nspp_point b)
{
    const float dx = (float)(a.x - b.x), dy = (float)(a.y - b.y);
    return sqrtf(dx * dx + dy * dy);
}

/* Heap of roadmap nodes by (cost, id): the fixed tie rule of graph.c. */
static bool rm_less(const nspp_roadmap_goal *cg, nspp_graph_index a, nspp_graph_index b)
{
    if (cg->cost[a] != cg->cost[b])
        return cg->cost[a] < cg->cost[b];
    return a < b;
}

static void rm_place(nspp_roadmap_goal *cg, int i, nspp_graph_index u)
{
    cg->heap[i] = u;
    cg->slot[u] = (nspp_graph_index)i;
}

static void rm_up(nspp_roadmap_goal *cg, int i)
{
    const nspp_graph_index u = cg->heap[i];
    while (i > 1 && rm_less(cg, u, cg->heap[i / 2])) {
        rm_place(cg, i, cg->heap[i / 2]);
        i /= 2;
    }
    rm_place(cg, i, u);
}

static void rm_down(nspp_roadmap_goal *cg, int i, int count)
{
    const nspp_graph_index u = cg->heap[i];
    for (;;) {
        int c = 2 * i;
        if (c > count)
            break;
        if (c + 1 <= count && rm_less(cg, cg->heap[c + 1], cg->heap[c]))
            c++;
        if (!rm_less(cg, cg->heap[c], u))
            break;
        rm_place(cg, i, cg->heap[c]);
        i = c;
    }
    rm_place(cg, i, u);
}

/* True when the next point of u needs no sight test: a roadmap link, or the goal seen
 * at attach (attach nodes keep cost == their distance to the goal and next NONE; an
 * offered goal is tested like any other jump). */
static bool adjacent(const nspp_roadmap *rm, nspp_graph_index u, nspp_graph_index v)
{
    if (v == NSPP_GRAPH_NONE)
        return false;
    for (int k = (int)rm->off[u]; k < (int)rm->off[u + 1]; k++)
        if (rm->adj[k] == v)
            return true;
    return false;
}

int nspp_roadmap_bucket(const nspp_roadmap *rm, nspp_point q)
{
    int bx = (q.x - rm->bounds.x0) / rm->bucket_w, by = (q.y - rm->bounds.y0) / rm->bucket_h;
    bx = bx < 0 ? 0 : bx >= NSPP_ROADMAP_BUCKETS ? NSPP_ROADMAP_BUCKETS - 1 : bx;
    by = by < 0 ? 0 : by >= NSPP_ROADMAP_BUCKETS ? NSPP_ROADMAP_BUCKETS - 1 : by;
    return by * NSPP_ROADMAP_BUCKETS + bx;
}

/* Slot of a settled node (0: never queued, as in graph.c). */
#define RM_SETTLED NSPP_GRAPH_NONE

nspp_status nspp_roadmap_goal_set(const nspp_roadmap *rm, nspp_roadmap_goal *cg, nspp_gvd_space *space,
                                  nspp_point goal, float radius_px)
{
    NSPP_ASSERT(rm != NULL && cg != NULL && space != NULL && radius_px > 0.0f);
    const int n = rm->n_nodes;
    cg->valid = false;
    cg->goal = goal;
    cg->n_attach = 0;
    cg->settled = 0;
    for (int u = 0; u < n; u++) {
        cg->cost[u] = INFINITY;
        cg->next[u] = NSPP_GRAPH_NONE;
        cg->slot[u] = 0;
    }
    /* Goal attach: visible roadmap nodes within the radius, doubled until one sees it. */
    const float span = (float)(rm->bounds.x1 - rm->bounds.x0) + (float)(rm->bounds.y1 - rm->bounds.y0);
    int count = 0;
    for (float r = radius_px; count == 0; r *= 2.0f) {
        for (int u = 0; u < n; u++) {
            const float d = dist_pt(rm->pt[u], goal);
            if (d > r || cg->slot[u] != 0 || !nspp_gvd_segment_free(space, rm->pt[u], goal))
                continue;
            cg->cost[u] = d;
            rm_place(cg, ++count, (nspp_graph_index)u);
            rm_up(cg, count);
        }
        if (r > span)
            break;
    }
    cg->n_attach = count;
    if (count == 0)
        return NSPP_ERR_NO_PATH;
    /* Dijkstra from the goal with the any-angle relaxation of graph.c (lazy Theta*): a
     * settled node u offers its neighbours its own next point (a node or the goal) on
     * trust; when a node is settled, the sight to its next point is checked once and on
     * failure it falls back to its best settled neighbour. next[] then names straight
     * segments that are free in the static layer, so a route to the goal is a few
     * visible jumps whose length tracks the distance a robot drives. */
    while (count > 0) {
        const nspp_graph_index u = cg->heap[1];
        cg->slot[u] = RM_SETTLED;
        cg->settled++;
        if (--count > 0) {
            cg->heap[1] = cg->heap[count + 1];
            rm_down(cg, 1, count);
        }
        const nspp_graph_index nu = cg->next[u];
        if (!adjacent(rm, u, nu) && !nspp_gvd_segment_free(space, rm->pt[u], nu == NSPP_GRAPH_NONE ? goal : rm->pt[nu])) {
            float best = INFINITY;
            nspp_graph_index from = NSPP_GRAPH_NONE;
            for (int k = (int)rm->off[u]; k < (int)rm->off[u + 1]; k++) {
                const nspp_graph_index nb = rm->adj[k];
                if (cg->slot[nb] != RM_SETTLED || nb == u)
                    continue;
                const float d = cg->cost[nb] + dist_pt(rm->pt[nb], rm->pt[u]);
                if (d < best) {
                    best = d;
                    from = nb;
                }
            }
            cg->cost[u] = best;
            cg->next[u] = from;
        }
        const nspp_graph_index w = cg->next[u];
        const nspp_point wp = w == NSPP_GRAPH_NONE ? goal : rm->pt[w];
        for (int k = (int)rm->off[u]; k < (int)rm->off[u + 1]; k++) {
            const nspp_graph_index v = rm->adj[k];
            if (cg->slot[v] == RM_SETTLED)
                continue;
            nspp_graph_index from = u;
            float d = cg->cost[u] + dist_pt(rm->pt[u], rm->pt[v]);
            const float dw = (w == NSPP_GRAPH_NONE ? 0.0f : cg->cost[w]) + dist_pt(wp, rm->pt[v]);
            /* Ties (collinear nodes along an aisle) take the farther point: longer jumps. */
            if (dw <= d) {
                from = w;
                d = dw;
            }
            if (!(d < cg->cost[v]))
                continue;
            cg->cost[v] = d;
            cg->next[v] = from;
            if (cg->slot[v] == 0) {
                rm_place(cg, ++count, v);
                rm_up(cg, count);
            } else {
                rm_up(cg, (int)cg->slot[v]);
            }
        }
    }
    cg->valid = true;
    return NSPP_OK;
}

#endif /* NSPP_ROADMAP_MAX_NODES > 0 */
