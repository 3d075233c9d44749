#include <math.h>

#include <nspp/roadmap.h>

#include "nspp_le32.h"

#if NSPP_ROADMAP_MAX_NODES > 0

nspp_status nspp_roadmap_build(nspp_roadmap *rm, nspp_roadmap_store *store, const nspp_map *map, const nspp_grid *grid, float clear_px,
                               const nspp_point *sites, int n, nspp_voronoi *vd, nspp_graph *g, uint32_t *nav,
                               uint32_t *scratch, int32_t *needed_nodes, int32_t *needed_links)
{
    NSPP_ASSERT(rm != NULL && store != NULL && map != NULL && grid != NULL && vd != NULL && g != NULL && nav != NULL &&
                scratch != NULL && needed_nodes != NULL && needed_links != NULL);
    *rm = (nspp_roadmap){0};
    rm->clear_px = clear_px;
    rm->bounds = map->bounds;
    rm->bucket = store->bucket;
    rm->pt = store->pt;
    rm->off = store->off;
    rm->adj = store->adj;
    store->off[0] = 0;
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
     * of a window are found in its buckets: store->bucket[b] .. store->bucket[b + 1]. */
    rm->bucket_w = (map->bounds.x1 - map->bounds.x0) / NSPP_ROADMAP_BUCKETS + 1;
    rm->bucket_h = (map->bounds.y1 - map->bounds.y0) / NSPP_ROADMAP_BUCKETS + 1;
    for (int k = 0; k <= NSPP_ROADMAP_BUCKETS * NSPP_ROADMAP_BUCKETS; k++)
        store->bucket[k] = 0;
    for (int i = 0; i < g->n_nodes; i++)
        if ((nav[i >> 5] >> (i & 31)) & 1u)
            store->bucket[nspp_roadmap_bucket(rm, g->pt[i]) + 1]++;
    for (int k = 0; k < NSPP_ROADMAP_BUCKETS * NSPP_ROADMAP_BUCKETS; k++)
        store->bucket[k + 1] = (nspp_graph_index)(store->bucket[k + 1] + store->bucket[k]);
    nspp_graph_index *const id = g->prev; /* vertex -> roadmap id (workspace) */
    for (int i = 0; i < g->n_nodes; i++) {
        id[i] = NSPP_GRAPH_NONE;
        if ((nav[i >> 5] >> (i & 31)) & 1u) {
            const int k = nspp_roadmap_bucket(rm, g->pt[i]);
            id[i] = store->bucket[k]++;
            store->pt[id[i]] = g->pt[i];
        }
    }
    for (int k = NSPP_ROADMAP_BUCKETS * NSPP_ROADMAP_BUCKETS; k > 0; k--)
        store->bucket[k] = store->bucket[k - 1];
    store->bucket[0] = 0;
    /* CSR over the kept links, both directions, in link order (fixed ties). */
    for (int u = 0; u <= m; u++)
        store->off[u] = 0;
    for (int e = 0; e < kept; e++) {
        store->off[id[g->link[e][0]] + 1]++;
        store->off[id[g->link[e][1]] + 1]++;
    }
    for (int u = 0; u < m; u++)
        store->off[u + 1] = (nspp_graph_index)(store->off[u + 1] + store->off[u]);
    for (int e = 0; e < kept; e++) {
        const nspp_graph_index a = id[g->link[e][0]], b = id[g->link[e][1]];
        store->adj[store->off[a]++] = b;
        store->adj[store->off[b]++] = a;
    }
    for (int u = m; u > 0; u--)
        store->off[u] = store->off[u - 1];
    store->off[0] = 0;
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
                                  nspp_point goal, float radius_px, nspp_graph_index *work)
{
    NSPP_ASSERT(rm != NULL && cg != NULL && space != NULL && radius_px > 0.0f && work != NULL);
    const int n = rm->n_nodes;
    cg->heap = work;
    cg->slot = work + n + 1;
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
    if (count == 0) {
        cg->heap = cg->slot = NULL; /* the workspace was the caller's for this call */
        return NSPP_ERR_NO_PATH;
    }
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
    cg->heap = cg->slot = NULL;
    cg->valid = true;
    return NSPP_OK;
}


/* ------------------------------------------------------------ the compiled roadmap */
/* docs/scale.md#the-compiled-roadmap: a little-endian header of NSPP_ROADMAP_BLOB_HEADER
 * bytes, the arrays pt, bucket, off, adj, then a CRC-32 of every byte before it. */

uint32_t nspp_roadmap_crc32(const uint8_t *buf, size_t len)
{
    uint32_t crc = 0xFFFFFFFFu;
    for (size_t k = 0; k < len; k++) {
        crc ^= buf[k];
        for (int b = 0; b < 8; b++)
            crc = (crc & 1u) ? (crc >> 1) ^ 0xEDB88320u : crc >> 1;
    }
    return crc ^ 0xFFFFFFFFu;
}

/* CRC-32 of one little-endian 32-bit value, continued from crc (uninverted state). */
static uint32_t crc_word(uint32_t crc, uint32_t v)
{
    uint8_t b[4];
    nspp_le32_put(b, v);
    for (int k = 0; k < 4; k++) {
        crc ^= b[k];
        for (int i = 0; i < 8; i++)
            crc = (crc & 1u) ? (crc >> 1) ^ 0xEDB88320u : crc >> 1;
    }
    return crc;
}

uint32_t nspp_roadmap_map_key(const nspp_map *map, float edge_spacing_px, float boundary_spacing_px)
{
    NSPP_ASSERT(map != NULL);
    uint32_t c = 0xFFFFFFFFu;
    c = crc_word(c, (uint32_t)map->shape);
    c = crc_word(c, (uint32_t)map->bounds.x0);
    c = crc_word(c, (uint32_t)map->bounds.y0);
    c = crc_word(c, (uint32_t)map->bounds.x1);
    c = crc_word(c, (uint32_t)map->bounds.y1);
    c = crc_word(c, nspp_f32_bits(edge_spacing_px));
    c = crc_word(c, nspp_f32_bits(boundary_spacing_px));
    c = crc_word(c, (uint32_t)map->n_obstacles);
    for (int i = 0; i < map->n_obstacles; i++) {
        c = crc_word(c, (uint32_t)map->obstacles[i].n);
        for (int k = 0; k < map->obstacles[i].n; k++) {
            c = crc_word(c, (uint32_t)map->obstacles[i].v[k].x);
            c = crc_word(c, (uint32_t)map->obstacles[i].v[k].y);
        }
    }
    return c ^ 0xFFFFFFFFu;
}

#define RM_NB (NSPP_ROADMAP_BUCKETS * NSPP_ROADMAP_BUCKETS + 1)
#define IDX_BYTES ((size_t)sizeof(nspp_graph_index))

/* Header offsets (docs/scale.md#the-compiled-roadmap). */
enum {
    H_MAGIC = 0, H_VERSION = 4, H_INDEX = 6, H_BUCKETS = 7, H_TOTAL = 8, H_NODES = 12, H_LINKS = 16, H_CLEAR = 20,
    H_RADIUS = 24, H_MARGIN = 28, H_CELL = 32, H_BOUNDS = 36, H_BUCKET_W = 52, H_BUCKET_H = 56, H_MAP_KEY = 60,
    H_MAX_NODES = 64, H_MAX_LINKS = 68
};
NSPP_STATIC_ASSERT(H_MAX_LINKS + 4 == NSPP_ROADMAP_BLOB_HEADER, "header layout");

static const uint8_t MAGIC[4] = {'N', 'S', 'R', 'M'};

/* Blob size of n nodes and l links (0 when it would not fit a size_t / 32 bits). */
static size_t blob_bytes(uint32_t n, uint32_t l)
{
    const uint64_t b = (uint64_t)NSPP_ROADMAP_BLOB_HEADER + 8u * (uint64_t)n +
                       IDX_BYTES * ((uint64_t)RM_NB + (uint64_t)n + 1u + 2u * (uint64_t)l);
    const uint64_t t = ((b + 3u) & ~(uint64_t)3u) + 4u; /* CRC on a 4-byte boundary */
    return t > 0xFFFFFFF0u ? 0 : (size_t)t;
}

size_t nspp_roadmap_blob_size(const nspp_roadmap *rm)
{
    NSPP_ASSERT(rm != NULL);
    return blob_bytes((uint32_t)rm->n_nodes, (uint32_t)rm->n_links);
}

static void put_idx(uint8_t *b, nspp_graph_index v)
{
    for (size_t k = 0; k < IDX_BYTES; k++)
        b[k] = (uint8_t)((uint32_t)v >> (8 * k));
}

nspp_status nspp_roadmap_save(const nspp_roadmap *rm, uint8_t *buf, size_t cap, size_t *len)
{
    NSPP_ASSERT(rm != NULL && len != NULL && (buf != NULL || cap == 0));
    const size_t total = nspp_roadmap_blob_size(rm);
    *len = total;
    if (rm->pt == NULL || rm->bucket == NULL || rm->off == NULL || rm->adj == NULL || rm->n_nodes < 0 ||
        rm->n_links < 0) /* no roadmap (a planner without a window never builds one) */
        return NSPP_ERR_INVALID;
    if (total == 0 || cap < total)
        return NSPP_ERR_CAPACITY;
    for (size_t k = 0; k < total; k++)
        buf[k] = 0;
    for (int k = 0; k < 4; k++)
        buf[H_MAGIC + k] = MAGIC[k];
    buf[H_VERSION] = (uint8_t)NSPP_ROADMAP_BLOB_VERSION;
    buf[H_VERSION + 1] = (uint8_t)(NSPP_ROADMAP_BLOB_VERSION >> 8);
    buf[H_INDEX] = (uint8_t)IDX_BYTES;
    buf[H_BUCKETS] = (uint8_t)NSPP_ROADMAP_BUCKETS;
    nspp_le32_put(buf + H_TOTAL, (uint32_t)total);
    nspp_le32_put(buf + H_NODES, (uint32_t)rm->n_nodes);
    nspp_le32_put(buf + H_LINKS, (uint32_t)rm->n_links);
    nspp_le32_put(buf + H_CLEAR, nspp_f32_bits(rm->clear_px));
    nspp_le32_put(buf + H_RADIUS, nspp_f32_bits(rm->radius_px));
    nspp_le32_put(buf + H_MARGIN, nspp_f32_bits(rm->margin_px));
    nspp_le32_put(buf + H_CELL, (uint32_t)rm->cell_px);
    nspp_le32_put(buf + H_BOUNDS, (uint32_t)rm->bounds.x0);
    nspp_le32_put(buf + H_BOUNDS + 4, (uint32_t)rm->bounds.y0);
    nspp_le32_put(buf + H_BOUNDS + 8, (uint32_t)rm->bounds.x1);
    nspp_le32_put(buf + H_BOUNDS + 12, (uint32_t)rm->bounds.y1);
    nspp_le32_put(buf + H_BUCKET_W, (uint32_t)rm->bucket_w);
    nspp_le32_put(buf + H_BUCKET_H, (uint32_t)rm->bucket_h);
    nspp_le32_put(buf + H_MAP_KEY, rm->map_key);
    nspp_le32_put(buf + H_MAX_NODES, (uint32_t)NSPP_ROADMAP_MAX_NODES);
    nspp_le32_put(buf + H_MAX_LINKS, (uint32_t)NSPP_ROADMAP_MAX_LINKS);
    uint8_t *w = buf + NSPP_ROADMAP_BLOB_HEADER;
    for (int i = 0; i < rm->n_nodes; i++, w += 8) {
        nspp_le32_put(w, (uint32_t)rm->pt[i].x);
        nspp_le32_put(w + 4, (uint32_t)rm->pt[i].y);
    }
    for (int k = 0; k < RM_NB; k++, w += IDX_BYTES)
        put_idx(w, rm->bucket[k]);
    for (int i = 0; i <= rm->n_nodes; i++, w += IDX_BYTES)
        put_idx(w, rm->off[i]);
    for (int k = 0; k < 2 * rm->n_links; k++, w += IDX_BYTES)
        put_idx(w, rm->adj[k]);
    nspp_le32_put(buf + total - 4, nspp_roadmap_crc32(buf, total - 4));
    return NSPP_OK;
}

/* A CSR-like array a[0 .. n] rising from 0 to top (the bucket index, the offsets). */
static bool rising(const nspp_graph_index *a, uint32_t n, uint32_t top)
{
    if (a[0] != 0 || a[n] != top)
        return false;
    for (uint32_t k = 0; k < n; k++)
        if (a[k + 1] < a[k])
            return false;
    return true;
}

static nspp_status load_fail(nspp_roadmap *rm, nspp_status st)
{
    *rm = (nspp_roadmap){0};
    return st;
}

nspp_status nspp_roadmap_load(nspp_roadmap *rm, const uint8_t *buf, size_t len)
{
    NSPP_ASSERT(rm != NULL && (buf != NULL || len == 0));
    *rm = (nspp_roadmap){0};
    if (len < (size_t)NSPP_ROADMAP_BLOB_HEADER + 4u)
        return NSPP_ERR_INVALID;
    for (int k = 0; k < 4; k++)
        if (buf[H_MAGIC + k] != MAGIC[k])
            return NSPP_ERR_INVALID;
    if (nspp_le32_get(buf + H_TOTAL) != len || (len & 3u) != 0)
        return NSPP_ERR_INVALID;
    if (nspp_le32_get(buf + len - 4) != nspp_roadmap_crc32(buf, len - 4))
        return NSPP_ERR_INVALID;
    /* The bytes are the ones written: now whether this build can use them. */
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    return NSPP_ERR_CONFIG; /* the arrays are used in place: little-endian hosts only */
#endif
    if ((uint32_t)buf[H_VERSION] + ((uint32_t)buf[H_VERSION + 1] << 8) != NSPP_ROADMAP_BLOB_VERSION ||
        buf[H_INDEX] != IDX_BYTES || buf[H_BUCKETS] != NSPP_ROADMAP_BUCKETS)
        return NSPP_ERR_CONFIG;
    if (((uintptr_t)buf & 3u) != 0)
        return NSPP_ERR_INVALID;
    const uint32_t n = nspp_le32_get(buf + H_NODES), l = nspp_le32_get(buf + H_LINKS);
    if (n > (uint32_t)NSPP_ROADMAP_MAX_NODES || l > (uint32_t)NSPP_ROADMAP_MAX_LINKS)
        return NSPP_ERR_CAPACITY;
    if (blob_bytes(n, l) != len)
        return NSPP_ERR_INVALID;
    const nspp_rect b = {(int32_t)nspp_le32_get(buf + H_BOUNDS), (int32_t)nspp_le32_get(buf + H_BOUNDS + 4),
                         (int32_t)nspp_le32_get(buf + H_BOUNDS + 8), (int32_t)nspp_le32_get(buf + H_BOUNDS + 12)};
    /* Bounds an exact predicate supports (|coordinate| < 2^30), non-empty. */
    const int32_t lim = 1 << 30;
    if (b.x0 <= -lim || b.y0 <= -lim || b.x1 >= lim || b.y1 >= lim || b.x0 >= b.x1 || b.y0 >= b.y1)
        return NSPP_ERR_INVALID;
    rm->n_nodes = (int)n;
    rm->n_links = (int)l;
    rm->bounds = b;
    rm->clear_px = nspp_bits_f32(nspp_le32_get(buf + H_CLEAR));
    rm->radius_px = nspp_bits_f32(nspp_le32_get(buf + H_RADIUS));
    rm->margin_px = nspp_bits_f32(nspp_le32_get(buf + H_MARGIN));
    rm->cell_px = (int32_t)nspp_le32_get(buf + H_CELL);
    rm->bucket_w = (int32_t)nspp_le32_get(buf + H_BUCKET_W);
    rm->bucket_h = (int32_t)nspp_le32_get(buf + H_BUCKET_H);
    rm->map_key = nspp_le32_get(buf + H_MAP_KEY);
    if (!(rm->radius_px > 0.0f) || !(rm->margin_px >= 0.0f) || !isfinite(rm->radius_px) ||
        !isfinite(rm->margin_px) || rm->clear_px != rm->radius_px + rm->margin_px || rm->cell_px < 1 ||
        rm->bucket_w != (b.x1 - b.x0) / NSPP_ROADMAP_BUCKETS + 1 ||
        rm->bucket_h != (b.y1 - b.y0) / NSPP_ROADMAP_BUCKETS + 1)
        return load_fail(rm, NSPP_ERR_INVALID);
    const uint8_t *r = buf + NSPP_ROADMAP_BLOB_HEADER;
    rm->pt = (const nspp_point *)(const void *)r; /* in place: the format is the host's layout */
    r += 8u * n;
    rm->bucket = (const nspp_graph_index *)(const void *)r;
    r += IDX_BYTES * RM_NB;
    rm->off = (const nspp_graph_index *)(const void *)r;
    r += IDX_BYTES * (n + 1u);
    rm->adj = (const nspp_graph_index *)(const void *)r;
    if (!rising(rm->bucket, RM_NB - 1, n) || !rising(rm->off, n, 2u * l))
        return load_fail(rm, NSPP_ERR_INVALID);
    for (uint32_t k = 0; k < 2u * l; k++)
        if (rm->adj[k] >= n)
            return load_fail(rm, NSPP_ERR_INVALID);
    for (int k = 0; k + 1 < RM_NB; k++)
        for (int i = (int)rm->bucket[k]; i < (int)rm->bucket[k + 1]; i++) {
            const nspp_point q = rm->pt[i];
            if (q.x < b.x0 || q.x > b.x1 || q.y < b.y0 || q.y > b.y1 || nspp_roadmap_bucket(rm, q) != k)
                return load_fail(rm, NSPP_ERR_INVALID);
        }
    return NSPP_OK;
}

#endif /* NSPP_ROADMAP_MAX_NODES > 0 */
