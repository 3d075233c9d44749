#include <math.h>

#include <nspp/geom.h>
#include <nspp/gvd.h>
#include <nspp/planner.h>
#include <nspp/shortcut.h>

#include "nspp_le32.h"

/* Exact clearance round-off accepted on the goal test, px. */
#define GOAL_EPS_PX 1e-3f
/* Waypoint tightening after Algorithm 1: sweeps and bisection halvings. */
#ifndef NSPP_PLANNER_BOTH_WAYS
#define NSPP_PLANNER_BOTH_WAYS 1
#endif
#ifndef NSPP_PLANNER_TIGHTEN_PASSES
#define NSPP_PLANNER_TIGHTEN_PASSES 3
#endif
#ifndef NSPP_PLANNER_TIGHTEN_STEPS
#define NSPP_PLANNER_TIGHTEN_STEPS 4
#endif
/* Half a cell diagonal: sqrt(2) / 2. */
#define HALF_DIAG 0.70710678f

nspp_planner_def nspp_planner_def_default(void)
{
    nspp_planner_def d;
    d.radius_px = 20.0f;
    d.margin_px = 2.0f;
    d.cell_px = NSPP_GRID_DEFAULT_CELL_PX;
    d.boundary_spacing_px = 0.0f;
    d.edge_spacing_px = 0.0f;
    d.disk_sites = 8;
    d.own_site = true;
    d.hysteresis_px = 4.0f;
    d.attach_radius_px = 0.0f;
    d.paper_strict = false;
    d.window_px = 0.0f;
    d.site_offset_px = 0.0f;
    d.narrow_gaps = false; /* docs/paper.md#narrow-gaps: measured, not the default */
    d.phase_hook = NULL;
    d.hook_ctx = NULL;
#if NSPP_ROADMAP_MAX_NODES > 0
    d.roadmap = NULL;
#endif
#if NSPP_PLANNER_FLOOR
    d.floor = NULL;
#endif
    return d;
}

#if NSPP_CAPACITY_INFO
/* Record which capacity ran out (nspp_planner_capacity) and return NSPP_ERR_CAPACITY.
 * Not inlined: one call per capacity check keeps the image small. */
__attribute__((noinline)) static nspp_status cap_fail(nspp_planner *p, nspp_limit limit, int32_t needed)
{
    p->cap.limit = limit;
    p->cap.needed = needed;
    /* Links, attach links and path points are counted until the stage stops. */
    p->cap.at_least = limit >= NSPP_LIMIT_GRAPH_LINKS && limit <= NSPP_LIMIT_PATH;
    return NSPP_ERR_CAPACITY;
}

#else /* compiled out (config.h, the firmware image): the status alone */
#define cap_fail(p, limit, needed) ((void)(p), (void)(limit), (void)(needed), NSPP_ERR_CAPACITY)
#endif

/* The Voronoi diagram just built, as the GVD stage reads it. */
static nspp_diagram diagram_of(const nspp_planner *p)
{
#if NSPP_VORONOI_CELLS
    const nspp_vor_index *cell_start = p->vd.cell_start, *cell_edges = NSPP_VORONOI_CELL_EDGES(&p->vd);
#else /* no cell lists (config.h): attach scans the edges for the site's own (same vertices) */
    const nspp_vor_index *cell_start = NULL, *cell_edges = NULL;
#endif
    const nspp_diagram dg = {p->vd.n_vertices, p->vd.n_edges, p->vd.vertices, p->vd.edges, cell_start, cell_edges};
    return dg;
}

/* Step 5: the diagram's free edges into the graph; a capacity names the limit it hit. */
static nspp_status prune(nspp_planner *p, nspp_gvd_space *space, const nspp_diagram *dg)
{
    int kept = 0;
    nspp_status st = nspp_gvd_build(&p->graph, space, dg, p->nav, p->scratch, &kept);
    p->stats.n_kept = kept;
    if (st == NSPP_ERR_CAPACITY) {
        const bool nodes = p->vd.n_vertices > NSPP_GRAPH_MAX_NODES - 2;
        st = cap_fail(p, nodes ? NSPP_LIMIT_GRAPH_NODES : NSPP_LIMIT_GRAPH_LINKS, nodes ? p->vd.n_vertices + 2 : kept + 1);
    }
    return st;
}

const char *nspp_limit_name(nspp_limit limit)
{
    static const char *const names[NSPP_LIMIT_COUNT] = {
        "none", "NSPP_MAX_OBSTACLES", "NSPP_MAX_POLY_VERTICES", "NSPP_GRID_MAX_CELLS", "NSPP_MAX_SITES",
        "NSPP_MAX_WINDOW_SITES",
        "NSPP_MAX_DISKS", "NSPP_GRAPH_MAX_NODES", "NSPP_GRAPH_MAX_LINKS", "NSPP_MAX_ATTACH", "NSPP_MAX_PATH",
        "NSPP_ROADMAP_MAX_NODES", "NSPP_ROADMAP_MAX_LINKS"};
    return (unsigned)limit < (unsigned)NSPP_LIMIT_COUNT ? names[limit] : "unknown";
}

const char *nspp_limit_what(nspp_limit limit)
{
    static const char *const what[NSPP_LIMIT_COUNT] = {
        "nothing", "obstacles", "polygon vertices", "grid cells", "sites", "window sites", "disks in view", "graph nodes",
        "graph links", "attach links", "path points", "roadmap nodes", "roadmap links"};
    return (unsigned)limit < (unsigned)NSPP_LIMIT_COUNT ? what[limit] : "unknown";
}

long nspp_limit_value(nspp_limit limit)
{
    static const long value[NSPP_LIMIT_COUNT] = {
        0, NSPP_MAX_OBSTACLES, NSPP_MAX_POLY_VERTICES, NSPP_GRID_MAX_CELLS, NSPP_MAX_SITES, NSPP_MAX_WINDOW_SITES,
        NSPP_MAX_DISKS,
        NSPP_GRAPH_MAX_NODES, NSPP_GRAPH_MAX_LINKS, NSPP_MAX_ATTACH, NSPP_MAX_PATH, NSPP_ROADMAP_MAX_NODES,
        NSPP_ROADMAP_MAX_LINKS};
    return (unsigned)limit < (unsigned)NSPP_LIMIT_COUNT ? value[limit] : 0;
}

static void phase(const nspp_planner *p, nspp_planner_phase ph)
{
    if (p->def.phase_hook != NULL)
        p->def.phase_hook(p->def.hook_ctx, ph);
}

/* The static sites and their roadmap-bucket index: the planner's own, or a compiled
 * floor's read in place (docs/scale.md#the-compiled-floor). */
#if NSPP_PLANNER_FLOOR
static const nspp_point *static_sites(const nspp_planner *p)
{
    return p->def.floor != NULL ? p->def.floor->site : p->sites;
}
static const nspp_graph_index *static_order(const nspp_planner *p)
{
    return p->def.floor != NULL ? p->def.floor->order : p->site_order;
}
static const nspp_graph_index *static_bucket(const nspp_planner *p)
{
    return p->def.floor != NULL ? p->def.floor->bucket : p->site_bucket;
}
static nspp_status floor_init(nspp_planner *p, const nspp_planner_def *def, const nspp_map *map);
#else
#define static_sites(p) ((const nspp_point *)(p)->sites)
#define static_order(p) ((const nspp_graph_index *)(p)->site_order)
#define static_bucket(p) ((const nspp_graph_index *)(p)->site_bucket)
#endif

#if NSPP_ROADMAP_MAX_NODES > 0
/* A windowed planner's static roadmap (docs/scale.md#the-static-roadmap): def->roadmap,
 * compiled on the host (docs/scale.md#the-compiled-roadmap), after the checks that it was
 * compiled for this map and def, used in place; or built here from the n static sites. */
static nspp_status static_roadmap(nspp_planner *p, const nspp_planner_def *def, const nspp_map *map,
                                  const nspp_point *sites, int n, uint32_t key)
{
    const nspp_rect b = map->bounds;
    if (def->roadmap != NULL) {
        const nspp_roadmap *c = def->roadmap;
        if (c->radius_px != def->radius_px || c->margin_px != def->margin_px || c->cell_px != def->cell_px ||
            c->clear_px != p->clear_px || c->map_key != key || c->bounds.x0 != b.x0 || c->bounds.y0 != b.y0 ||
            c->bounds.x1 != b.x1 || c->bounds.y1 != b.y1 || c->pt == NULL)
            return NSPP_ERR_CONFIG;
        p->rm = *c; /* the view only: the arrays stay where they are */
        return NSPP_OK;
    }
#if NSPP_ROADMAP_BUILD
    int32_t need_nodes = 0, need_links = 0;
    const nspp_status st = nspp_roadmap_build(&p->rm, &p->rm_store, map, &p->grid, p->clear_px, sites, n, &p->vd,
                                              &p->graph, p->nav, p->scratch, &need_nodes, &need_links);
    nspp_graph_reset(&p->graph);
    if (st == NSPP_ERR_CAPACITY)
        return cap_fail(p, need_nodes > 0 ? NSPP_LIMIT_ROADMAP_NODES : NSPP_LIMIT_ROADMAP_LINKS,
                        need_nodes > 0 ? need_nodes : need_links);
    if (st != NSPP_OK)
        return st;
    p->rm.radius_px = def->radius_px;
    p->rm.margin_px = def->margin_px;
    p->rm.cell_px = def->cell_px;
    p->rm.map_key = key;
    return NSPP_OK;
#else
    (void)sites;
    (void)n;
    return NSPP_ERR_INVALID; /* no store (NSPP_ROADMAP_BUILD 0): a compiled roadmap is needed */
#endif
}
#endif

NSPP_CONFIG_DEFINE_SYMBOL

nspp_status (nspp_planner_init)(nspp_planner *p, const nspp_planner_def *def, const nspp_map *map,
                                size_t sizeof_planner)
{
    NSPP_CONFIG_CHECK(nspp_planner, sizeof_planner);
    NSPP_ASSERT(p != NULL && def != NULL && map != NULL);
    NSPP_ASSERT(map->obstacles != NULL || map->n_obstacles == 0);
    if (!(def->radius_px > 0.0f) || !(def->margin_px >= 0.0f) || def->cell_px < 1 || def->disk_sites < 0 ||
        !(def->boundary_spacing_px >= 0.0f) || !(def->edge_spacing_px >= 0.0f) || !(def->hysteresis_px >= 0.0f) ||
        !(def->attach_radius_px >= 0.0f) || !isfinite(def->radius_px) || !isfinite(def->margin_px))
        return NSPP_ERR_INVALID;
#if NSPP_PLANNER_SITE_OFFSET
    if (!(def->site_offset_px >= 0.0f && def->site_offset_px < 1e9f))
        return NSPP_ERR_INVALID;
#endif
    p->cap.limit = NSPP_LIMIT_NONE;
    if (map->n_obstacles < 0)
        return NSPP_ERR_INVALID;
#if NSPP_MAX_WINDOW_SITES > 0
    if (!(def->window_px == 0.0f || def->window_px >= 1.0f))
        return NSPP_ERR_INVALID;
#if NSPP_AGENT_STUCK_WINDOW && NSPP_ROADMAP_MAX_NODES > 0
    p->splice_off = false;
#endif
#if NSPP_AGENT_FULL_RETRY
    p->full_off = false;
#endif
#endif
    if (map->n_obstacles > NSPP_MAX_OBSTACLES)
        return cap_fail(p, NSPP_LIMIT_OBSTACLES, map->n_obstacles);
    p->def = *def;
    p->map = map;
    p->clear_px = def->radius_px + def->margin_px;
    p->grid_clear_px = p->clear_px + HALF_DIAG * (float)def->cell_px;
    p->n_static_sites = 0;
    p->n_sites = 0;
    p->start_node = p->goal_node = -1;
    p->n_route = 0;
    p->stats = (nspp_planner_stats){0};

#if NSPP_PLANNER_FLOOR
    if (def->floor != NULL) /* compiled on the host: grid and sites read in place */
        return floor_init(p, def, map);
#endif
    nspp_status st = nspp_grid_init(&p->grid, map->bounds, def->cell_px);
    if (st == NSPP_ERR_CAPACITY)
        return cap_fail(p, NSPP_LIMIT_GRID_CELLS, p->grid.w > INT32_MAX / p->grid.h ? INT32_MAX : p->grid.w * p->grid.h);
    if (st != NSPP_OK)
        return st;
    const nspp_rect b = map->bounds;
    if (map->shape == NSPP_WORLD_CIRCLE) {
        const nspp_vec c = {0.5f * (float)(b.x0 + b.x1), 0.5f * (float)(b.y0 + b.y1)};
        const float w = (float)(b.x1 - b.x0), h = (float)(b.y1 - b.y0);
        st = nspp_grid_add_boundary_circle(&p->grid, NSPP_LAYER_STATIC, c, 0.5f * (w < h ? w : h), p->grid_clear_px);
    } else {
        st = nspp_grid_add_boundary_rect(&p->grid, NSPP_LAYER_STATIC, b, p->grid_clear_px);
    }
    if (st != NSPP_OK)
        return st;
    for (int i = 0; i < map->n_obstacles; i++) {
        st = nspp_grid_add_polygon(&p->grid, NSPP_LAYER_STATIC, map->obstacles[i].v, map->obstacles[i].n,
                                   p->grid_clear_px);
        if (st == NSPP_ERR_CAPACITY) /* the static layer exists: a polygon of too many vertices */
            return cap_fail(p, NSPP_LIMIT_POLY_VERTICES, map->obstacles[i].n);
        if (st != NSPP_OK)
            return st;
    }
    const float diam = 2.0f * def->radius_px;
    const float edge_sp = def->edge_spacing_px > 0.0f ? def->edge_spacing_px : diam;
    const float bound_sp = def->boundary_spacing_px > 0.0f ? def->boundary_spacing_px : 2.0f * diam;
    int n = 0;
    /* On the dilated outline, or site_offset_px out (docs/paper.md#site-offset). */
#if NSPP_PLANNER_SITE_OFFSET
    const float site_d = def->site_offset_px > 0.0f ? def->site_offset_px : p->grid_clear_px;
#else
    const float site_d = p->grid_clear_px;
#endif
    st = nspp_gvd_sites_static(map, site_d, edge_sp, bound_sp, p->sites, NSPP_MAX_SITES, &n);
    if (st == NSPP_ERR_CAPACITY)
        return cap_fail(p, NSPP_LIMIT_SITES, n);
    if (st != NSPP_OK)
        return st;
    p->n_static_sites = n;
    p->n_sites = n;
    p->stats.n_static_sites = n;
#if NSPP_ROADMAP_MAX_NODES > 0
    /* The static part once (docs/scale.md#the-static-roadmap): the roadmap a long leg is
     * spliced into. Only for windowed planners: the paper's plans never read it. */
    p->rm = (nspp_roadmap){0};
    p->rm_goal.valid = false;
    if (def->window_px > 0.0f) {
        const uint32_t key = nspp_roadmap_map_key(map, edge_sp, bound_sp);
        st = static_roadmap(p, def, map, p->sites, n, key);
        if (st != NSPP_OK)
            return st;
        p->stats.n_roadmap_nodes = p->rm.n_nodes;
        /* The static sites by roadmap bucket (a counting sort, stable), so a splice's
         * window finds its sites in its buckets. */
        for (int k = 0; k <= NSPP_ROADMAP_BUCKETS * NSPP_ROADMAP_BUCKETS; k++)
            p->site_bucket[k] = 0;
        for (int i = 0; i < n; i++)
            p->site_bucket[nspp_roadmap_bucket(&p->rm, p->sites[i]) + 1]++;
        for (int k = 0; k < NSPP_ROADMAP_BUCKETS * NSPP_ROADMAP_BUCKETS; k++)
            p->site_bucket[k + 1] = (nspp_graph_index)(p->site_bucket[k + 1] + p->site_bucket[k]);
        for (int i = 0; i < n; i++)
            p->site_order[p->site_bucket[nspp_roadmap_bucket(&p->rm, p->sites[i])]++] = (nspp_graph_index)i;
        for (int k = NSPP_ROADMAP_BUCKETS * NSPP_ROADMAP_BUCKETS; k > 0; k--)
            p->site_bucket[k] = p->site_bucket[k - 1];
        p->site_bucket[0] = 0;
    }
#endif
    return NSPP_OK;
}

/* ------------------------------------------------------------------ helpers */

/* Sight test for the search from the target: a is nearer the target, so swap to keep
 * the start -> target order the free-space rules expect. */
static bool sight_reversed(void *space, nspp_point a, nspp_point b)
{
    return nspp_gvd_segment_free((nspp_gvd_space *)space, b, a);
}

static float path_length(const nspp_point *pts, int n)
{
    float len = 0.0f;
    for (int i = 0; i + 1 < n; i++) {
        const float dx = (float)(pts[i + 1].x - pts[i].x), dy = (float)(pts[i + 1].y - pts[i].y);
        len += sqrtf(dx * dx + dy * dy);
    }
    return len;
}

/* Not inlined: called twice per plan, and each inlined copy carries the 64-bit loop
 * (flash the firmware image cannot spare). */
__attribute__((noinline)) static int nearest_site(const nspp_point *sites, int n, nspp_point q)
{
    int best = -1;
    int64_t bd = 0;
    for (int i = 0; i < n; i++) {
        const int64_t dx = (int64_t)sites[i].x - q.x, dy = (int64_t)sites[i].y - q.y;
        const int64_t d = dx * dx + dy * dy;
        if (best < 0 || d < bd) { /* first of equals: fixed tie rule */
            best = i;
            bd = d;
        }
    }
    return best;
}

/* Hysteresis candidate: the previous path re-validated from the current start.
 * start -> the farthest free point of prev[1 ..] (Algorithm 1's first step), then
 * prev's own segments, all re-checked. Returns the candidate's point count or 0. */
static int revalidate_prev(nspp_gvd_space *s, const nspp_path *prev, nspp_point start, nspp_point goal, nspp_path *cand)
{
    if (prev == NULL || prev->n < 2 || prev->n > NSPP_MAX_PATH)
        return 0;
    const nspp_point last = prev->p[prev->n - 1];
    if (last.x != goal.x || last.y != goal.y)
        return 0;
    int j = -1;
    for (int k = prev->n - 1; k >= 1; k--) {
        if (nspp_gvd_segment_free(s, start, prev->p[k])) {
            j = k;
            break;
        }
    }
    if (j < 0)
        return 0;
    for (int k = j; k + 1 < prev->n; k++)
        if (!nspp_gvd_segment_free(s, prev->p[k], prev->p[k + 1]))
            return 0;
    int n = 0;
    cand->p[n++] = start;
    for (int k = j; k < prev->n; k++)
        cand->p[n++] = prev->p[k];
    cand->n = n;
    return n;
}

static nspp_status finish(nspp_planner *p, nspp_status st, nspp_path *out)
{
    if (st != NSPP_OK)
        out->n = 0;
    p->stats.status = st;
    p->stats.n_path = out->n;
    p->stats.path_len_px = st == NSPP_OK ? path_length(out->p, out->n) : 0.0f;
    phase(p, NSPP_PHASE_DONE);
    return st;
}

/* ------------------------------------------------------------------ plan */

#if NSPP_MAX_WINDOW_SITES > 0
/* The window of one plan (docs/scale.md): the box of start and goal grown by window_px,
 * inside the map. Its static sites are copied to wsites (past the capacity only counted):
 * returns their count, or -1 when the window is the whole map (no window: the paper's
 * full diagram, the same sites in the same order). */
static int window_sites(nspp_planner *p, nspp_point start, nspp_point goal, nspp_rect *w)
{
    const nspp_rect b = p->map->bounds;
    const float g = p->def.window_px;
    const float x0 = (float)(start.x < goal.x ? start.x : goal.x) - g, x1 = (float)(start.x > goal.x ? start.x : goal.x) + g;
    const float y0 = (float)(start.y < goal.y ? start.y : goal.y) - g, y1 = (float)(start.y > goal.y ? start.y : goal.y) + g;
    *w = b;
    if (x0 > (float)b.x0)
        w->x0 = (int32_t)x0;
    if (x1 < (float)b.x1)
        w->x1 = (int32_t)x1;
    if (y0 > (float)b.y0)
        w->y0 = (int32_t)y0;
    if (y1 < (float)b.y1)
        w->y1 = (int32_t)y1;
    if (w->x0 == b.x0 && w->x1 == b.x1 && w->y0 == b.y0 && w->y1 == b.y1)
        return -1;
    int m = 0;
    const nspp_point *ss = static_sites(p);
    for (int i = 0; i < p->n_static_sites; i++) {
        const nspp_point q = ss[i];
        if (q.x < w->x0 || q.x > w->x1 || q.y < w->y0 || q.y > w->y1)
            continue;
        if (m < NSPP_MAX_WINDOW_SITES)
            p->wsites[m] = q;
        m++;
    }
    return m;
}
#endif

#if NSPP_MAX_WINDOW_SITES > 0
enum { PLAN_FULL = 0, PLAN_WINDOW, PLAN_SPLICE };
static nspp_status plan_once(nspp_planner *p, const nspp_view *view, nspp_point start, nspp_point goal,
                             nspp_path *out, int mode);
#if NSPP_ROADMAP_MAX_NODES > 0
static bool splice_leg(const nspp_planner *p, nspp_point start, nspp_point goal);
static nspp_status splice(nspp_planner *p, const nspp_view *view, nspp_gvd_space *space, nspp_point start,
                          nspp_point goal, nspp_path *out);
#endif

static nspp_status plan_modes(nspp_planner *p, const nspp_view *view, nspp_point start, nspp_point goal,
                              nspp_path *out)
{
    if (p->def.window_px > 0.0f) {
#if NSPP_ROADMAP_MAX_NODES > 0
#if NSPP_AGENT_STUCK_WINDOW
        const bool splice_on = !p->splice_off;
#else
        const bool splice_on = true;
#endif
        if (splice_on && splice_leg(p, start, goal)) {
            const nspp_status st = plan_once(p, view, start, goal, out, PLAN_SPLICE);
            /* No exit reachable from the window: the leg's own window, then the full
             * diagram, decide. */
            if (st != NSPP_ERR_NO_PATH || !p->stats.spliced)
                return st;
        }
#endif
        const nspp_status st = plan_once(p, view, start, goal, out, PLAN_WINDOW);
        /* No route inside the window (a way round leaves it): the full diagram decides,
         * unless the caller has it off for now (docs/paper.md#full-diagram-retry). */
        if (st != NSPP_ERR_NO_PATH || !p->stats.windowed)
            return st;
#if NSPP_AGENT_FULL_RETRY
        if (p->full_off) {
            p->stats.full_skipped = true;
            return st;
        }
#endif
        const nspp_status fs = plan_once(p, view, start, goal, out, PLAN_FULL);
        p->stats.fell_back = true;
        return fs;
    }
    return plan_once(p, view, start, goal, out, PLAN_FULL);
}

#if NSPP_AGENT_FULL_RETRY
void nspp_planner_full_fallback(nspp_planner *p, bool on)
{
    NSPP_ASSERT(p != NULL);
    p->full_off = !on;
}
#endif

#if NSPP_AGENT_STUCK_WINDOW && NSPP_ROADMAP_MAX_NODES > 0
void nspp_planner_splice(nspp_planner *p, bool on)
{
    NSPP_ASSERT(p != NULL);
    p->splice_off = !on;
}
#endif

/* One plan; PLAN_WINDOW: in the window of window_sites when it is not the whole map;
 * PLAN_SPLICE: the local GVD around the start spliced into the static roadmap. */
static nspp_status plan_once(nspp_planner *p, const nspp_view *view, nspp_point start, nspp_point goal,
                             nspp_path *out, int mode)
#else /* no window in this build (config.h): one plan, the whole map's diagram */
static nspp_status plan_modes(nspp_planner *p, const nspp_view *view, nspp_point start, nspp_point goal,
                              nspp_path *out)
#endif
{
    NSPP_ASSERT(p != NULL && view != NULL && out != NULL && p->map != NULL);
    NSPP_ASSERT(view->disks != NULL || view->n_disks == 0);
    const bool strict = p->def.paper_strict;
    const int n_static = p->n_static_sites;
    p->stats = (nspp_planner_stats){0};
    p->stats.n_static_sites = n_static;
    p->start_node = p->goal_node = -1;
    p->n_route = 0;
    out->n = 0;
    phase(p, NSPP_PHASE_SITES);

    if (view->n_disks < 0)
        return finish(p, NSPP_ERR_INVALID, out);
    if (view->n_disks > NSPP_MAX_DISKS)
        return finish(p, cap_fail(p, NSPP_LIMIT_DISKS, view->n_disks), out);
    for (int k = 0; k < view->n_disks; k++) {
        const nspp_disk d = view->disks[k];
        if (!isfinite(d.c.x) || !isfinite(d.c.y) || !isfinite(d.r) || d.r < 0.0f)
            return finish(p, NSPP_ERR_INVALID, out);
    }
    /* Target inside a dilated static obstacle or outside the world: a data error. */
#if NSPP_ROADMAP_MAX_NODES > 0
    /* Free cells of the static layer (dilated by more than radius + margin) prove both
     * tests below without the O(polygon vertices) exact distances: large floors. */
    const bool goal_cells_free = nspp_grid_segment_free(&p->grid, goal, goal);
    const bool start_cells_free = nspp_grid_segment_free(&p->grid, start, start);
#else
    const bool goal_cells_free = false, start_cells_free = false;
#endif
    if (!goal_cells_free && nspp_gvd_static_clearance(p->map, nspp_vec_of(goal)) < p->clear_px - GOAL_EPS_PX)
        return finish(p, NSPP_ERR_INVALID, out);
    /* Start outside the world or inside an obstacle itself (within the margin is fine:
     * escape). */
    if (!start_cells_free && !(nspp_gvd_static_clearance(p->map, nspp_vec_of(start)) > 0.0f))
        return finish(p, NSPP_ERR_INVALID, out);

    nspp_gvd_space space;
    nspp_gvd_space_init(&space, p->map, &p->grid, view->disks, view->n_disks, p->clear_px, start, goal);
#if NSPP_GVD_NARROW_GAPS
    space.narrow_gaps = p->def.narrow_gaps && !strict; /* docs/paper.md#narrow-gaps */
#endif
    p->stats.escape = space.start_inside != 0;
    p->stats.slack = space.start_slack || space.goal_slack;
    if (strict)
        space.start_inside = 0; /* literal paper: no escape from a dilated disk */
    /* A higher-priority robot or mover on the target: no route in this view (yet). */
    const nspp_vec gv = nspp_vec_of(goal);
    for (int k = 0; k < view->n_disks; k++) {
        const float R = view->disks[k].r + p->clear_px;
        const float dx = gv.x - view->disks[k].c.x, dy = gv.y - view->disks[k].c.y;
        if (dx * dx + dy * dy < R * R) {
            p->stats.n_tests = space.n_tests;
            return finish(p, NSPP_ERR_NO_PATH, out);
        }
    }

    /* The straight segment first (docs/paper.md#goal-attach). */
    if (!strict && nspp_gvd_segment_free(&space, start, goal)) {
        out->p[0] = start;
        out->p[1] = goal;
        out->n = 2;
        p->stats.straight = true;
        p->stats.n_tests = space.n_tests;
        return finish(p, NSPP_OK, out);
    }

    /* Step 3: dynamic sites after the static ones, then the robot's own centre; with a
     * window (docs/scale.md), after the static sites inside it. Step 4: the diagram. */
#if NSPP_MAX_WINDOW_SITES > 0
#if NSPP_ROADMAP_MAX_NODES > 0
    p->stats.n_roadmap_nodes = p->rm.n_nodes;
    if (mode == PLAN_SPLICE)
        return splice(p, view, &space, start, goal, out);
#endif
    nspp_point *sites = p->sites;
    const nspp_rect *vb = &p->map->bounds;
    int n = n_static, cap = NSPP_MAX_SITES;
    nspp_limit cap_limit = NSPP_LIMIT_SITES;
    if (mode == PLAN_WINDOW) {
        const int m = window_sites(p, start, goal, &p->wbox);
        if (m >= 0) {
            vb = &p->wbox;
            sites = p->wsites;
            n = m;
            cap = NSPP_MAX_WINDOW_SITES;
            cap_limit = NSPP_LIMIT_WINDOW_SITES;
            p->stats.windowed = true;
        }
    }
#if NSPP_PLANNER_FLOOR
    /* The full diagram of a compiled floor: its static sites first, as init would have
     * placed them (more than NSPP_MAX_SITES: counted below, not written). */
    if (sites == p->sites && p->def.floor != NULL && n_static <= NSPP_MAX_SITES) {
        for (int i = 0; i < n_static; i++)
            p->sites[i] = p->def.floor->site[i];
    }
#endif
    nspp_status st = nspp_gvd_sites_disks(view->disks, view->n_disks, p->clear_px, p->def.disk_sites, *vb, sites, cap,
                                          &n);
    int own = -1;
    const int need = n + (p->def.own_site ? 1 : 0); /* every site this view places */
    if (st == NSPP_ERR_CAPACITY || need > cap)
        return finish(p, cap_fail(p, cap_limit, need), out);
    if (st != NSPP_OK) /* INVALID: the disks were checked above, so never expected */
        return finish(p, st, out);
    if (p->def.own_site) {
        own = n;
        sites[n++] = start;
    }
    p->n_sites = n;
    p->stats.n_sites = n;
    phase(p, NSPP_PHASE_VORONOI);
    st = nspp_voronoi_build(&p->vd, sites, n, *vb);
#else /* no window (config.h): the map's static sites, the map's bounds */
    nspp_point *const sites = p->sites;
    int n = n_static;
    nspp_status st = nspp_gvd_sites_disks(view->disks, view->n_disks, p->clear_px, p->def.disk_sites,
                                          p->map->bounds, p->sites, NSPP_MAX_SITES, &n);
    int own = -1;
    const int need = n + (p->def.own_site ? 1 : 0); /* every site this view places */
    if (st == NSPP_ERR_CAPACITY || need > NSPP_MAX_SITES)
        return finish(p, cap_fail(p, NSPP_LIMIT_SITES, need), out);
    if (st != NSPP_OK) /* INVALID: the disks were checked above, so never expected */
        return finish(p, st, out);
    if (p->def.own_site) {
        own = n;
        p->sites[n++] = start;
    }
    p->n_sites = n;
    p->stats.n_sites = n;
    phase(p, NSPP_PHASE_VORONOI);
    st = nspp_voronoi_build(&p->vd, p->sites, n, p->map->bounds);
#endif
    if (st != NSPP_OK)
        return finish(p, st, out);
    p->stats.n_vertices = p->vd.n_vertices;
    p->stats.n_edges = p->vd.n_edges;

    /* Step 5. */
    phase(p, NSPP_PHASE_PRUNE);
    const nspp_diagram dg = diagram_of(p);
    st = prune(p, &space, &dg);
    if (st != NSPP_OK)
        return finish(p, st, out);

    /* Step 6. */
    phase(p, NSPP_PHASE_ATTACH);
    p->start_node = p->graph.n_nodes;
    p->goal_node = p->start_node + 1;
    (void)nspp_graph_add_node(&p->graph, start); /* room reserved by nspp_gvd_build */
    (void)nspp_graph_add_node(&p->graph, goal);
    const float radius = strict ? 0.0f
                       : p->def.attach_radius_px > 0.0f ? p->def.attach_radius_px
                                                        : 6.0f * p->def.radius_px;
    const int start_site = own >= 0 ? p->vd.site_rep[own] : p->vd.site_rep[nearest_site(sites, n, start)];
    const int goal_site = n > 0 ? p->vd.site_rep[nearest_site(sites, n, goal)] : -1;
    int na = 0;
    st = nspp_gvd_attach(&p->graph, &space, &dg, p->nav, p->scratch, p->start_node, start_site, false, radius, NSPP_MAX_ATTACH,
                         &na);
    p->stats.n_attach_start = na;
    if (st == NSPP_OK) {
        st = nspp_gvd_attach(&p->graph, &space, &dg, p->nav, p->scratch, p->goal_node, goal_site, true, radius, NSPP_MAX_ATTACH,
                             &na);
        p->stats.n_attach_goal = na;
    }
    if (st == NSPP_ERR_CAPACITY) {
        const bool links = p->graph.n_links >= NSPP_GRAPH_MAX_LINKS;
        st = cap_fail(p, links ? NSPP_LIMIT_GRAPH_LINKS : NSPP_LIMIT_ATTACH, (links ? p->graph.n_links : NSPP_MAX_ATTACH) + 1);
    }
    if (st != NSPP_OK) {
        p->stats.n_tests = space.n_tests;
        return finish(p, st, out);
    }

    /* Step 7. Not strict: any-angle relaxation, searched from both ends (below). */
    phase(p, NSPP_PHASE_DIJKSTRA);
    int nr = 0, nr2 = 0;
    float route_len = 0.0f, route_len2 = 0.0f;
    if (strict)
        st = nspp_graph_shortest_path(&p->graph, p->start_node, p->goal_node, p->route, NSPP_GRAPH_MAX_NODES, &nr,
                                      &route_len);
    else
        st = nspp_graph_shortest_path_any_angle(&p->graph, p->start_node, p->goal_node, nspp_gvd_segment_free_cb,
                                                &space, p->route, NSPP_GRAPH_MAX_NODES, &nr, &route_len);
    nspp_status st2 = NSPP_ERR_NO_PATH;
    if (st == NSPP_OK && !strict && NSPP_PLANNER_BOTH_WAYS) {
        /* The search from the target (sight tests keep the start -> target order, so
         * the escape rules still apply) can settle on another way round an obstacle;
         * the shorter final path wins. */
        st2 = nspp_graph_shortest_path_any_angle(&p->graph, p->goal_node, p->start_node, sight_reversed, &space,
                                                 p->route2, NSPP_GRAPH_MAX_NODES, &nr2, &route_len2);
        for (int k = 0; k < nr2 / 2; k++) {
            const nspp_graph_index t = p->route2[k];
            p->route2[k] = p->route2[nr2 - 1 - k];
            p->route2[nr2 - 1 - k] = t;
        }
    }
    p->n_route = nr;
    p->stats.n_route = nr;
    p->stats.route_len_px = route_len;
    if (st != NSPP_OK) {
        p->stats.n_tests = space.n_tests;
        return finish(p, st, out);
    }

    /* Step 8: Algorithm 1 (+ tightening), then hysteresis against the previous plan. */
    phase(p, NSPP_PHASE_SHORTCUT);
    int np = 0;
    st = nspp_shortcut_path(p->graph.pt, p->route, nr, nspp_gvd_segment_free_cb, &space, out->p, NSPP_MAX_PATH,
                            &np);
    out->n = np;
    /* Same route from both ends (the usual case): nothing to compare. */
    if (st2 == NSPP_OK && nr2 == nr) {
        bool same = true;
        for (int k = 0; k < nr && same; k++)
            same = p->route[k] == p->route2[k];
        if (same)
            st2 = NSPP_ERR_NO_PATH;
    }
    if (st2 == NSPP_OK) {
        /* Both ends' routes through Algorithm 1; the shorter one (forward on ties) is
         * the way round the obstacles, tightened below. */
        nspp_path alt;
        if (nspp_shortcut_path(p->graph.pt, p->route2, nr2, nspp_gvd_segment_free_cb, &space, alt.p, NSPP_MAX_PATH,
                               &alt.n) == NSPP_OK &&
            (st != NSPP_OK || path_length(alt.p, alt.n) < path_length(out->p, out->n) - 1e-2f)) {
            *out = alt;
            st = NSPP_OK;
            for (int k = 0; k < nr2; k++)
                p->route[k] = p->route2[k];
            p->n_route = nr2;
            p->stats.n_route = nr2;
            p->stats.route_len_px = route_len2;
        }
    }
    if (st == NSPP_ERR_CAPACITY)
        st = cap_fail(p, NSPP_LIMIT_PATH, NSPP_MAX_PATH + 1);
    if (st == NSPP_OK && !strict)
        nspp_shortcut_tighten(out->p, &out->n, NSPP_MAX_PATH, nspp_gvd_segment_free_cb, &space,
                          NSPP_PLANNER_TIGHTEN_PASSES, NSPP_PLANNER_TIGHTEN_STEPS);
    if (st == NSPP_OK && !strict && view->prev != NULL) {
        nspp_path cand; /* filled by revalidate_prev when it returns > 0 */
        if (revalidate_prev(&space, view->prev, start, goal, &cand) > 0 &&
            path_length(cand.p, cand.n) <= path_length(out->p, out->n) + p->def.hysteresis_px) {
            *out = cand;
            p->stats.kept_prev = true;
        }
    }
    p->stats.n_tests = space.n_tests;
    return finish(p, st, out);
}

nspp_status nspp_planner_plan(nspp_planner *p, const nspp_view *view, nspp_point start, nspp_point goal,
                              nspp_path *out)
{
    const nspp_status st = plan_modes(p, view, start, goal, out);
#if NSPP_PLANNER_SITE_OFFSET
    /* The static sites off the dilated outline (docs/paper.md#site-offset) lie nearer the
     * robot than its clearance: in a corridor the robot's own site then makes its cell's
     * edges bisectors between the robot and one wall's row of sites, off the centre line
     * and in blocked cells, and a start at the corridor's mouth can see only the
     * vertices on the open side. No route with the own site: the diagram without it
     * decides (docs/paper.md#own-site-retry). */
    if (st == NSPP_ERR_NO_PATH && p->def.own_site && !p->def.paper_strict && p->def.site_offset_px > 0.0f &&
        p->stats.n_vertices > 0) {
        p->def.own_site = false;
        const nspp_status st2 = plan_modes(p, view, start, goal, out);
        p->def.own_site = true;
        p->stats.own_site_retry = true;
        return st2;
    }
#endif
    return st;
}

#if NSPP_ROADMAP_MAX_NODES > 0
/* ------------------------------------------------------------------ splice */

/* A long leg (docs/scale.md#the-static-roadmap): the goal lies outside the window around
 * the start, so the leg's own window (the box of both grown by window_px) would grow
 * with the leg; inside it, that window is at most three windows wide. */
static bool splice_leg(const nspp_planner *p, nspp_point start, nspp_point goal)
{
    if (p->rm.n_nodes == 0 || p->def.paper_strict)
        return false;
    const float w = p->def.window_px;
    const float dx = fabsf((float)goal.x - (float)start.x), dy = fabsf((float)goal.y - (float)start.y);
    return dx > w || dy > w;
}

static bool in_box(const nspp_rect *w, nspp_point q)
{
    return q.x >= w->x0 && q.x <= w->x1 && q.y >= w->y0 && q.y <= w->y1;
}

/* The point where the segment a -> b (a inside w, b outside) leaves w, rounded: the
 * part of an exit's jump this view's test covers (the jump is free in the static layer;
 * the disks beyond the window are the next plans'). */
static nspp_point clip_to_box(const nspp_rect *w, nspp_point a, nspp_point b)
{
    const float dx = (float)(b.x - a.x), dy = (float)(b.y - a.y);
    float t = 1.0f;
    if (dx > 0.0f && (float)w->x1 < (float)b.x)
        t = fminf(t, ((float)w->x1 - (float)a.x) / dx);
    if (dx < 0.0f && (float)w->x0 > (float)b.x)
        t = fminf(t, ((float)w->x0 - (float)a.x) / dx);
    if (dy > 0.0f && (float)w->y1 < (float)b.y)
        t = fminf(t, ((float)w->y1 - (float)a.y) / dy);
    if (dy < 0.0f && (float)w->y0 > (float)b.y)
        t = fminf(t, ((float)w->y0 - (float)a.y) / dy);
    return nspp_gvd_round((nspp_vec){(float)a.x + t * dx, (float)a.y + t * dy});
}

/* docs/paper.md#static-roadmap. The splice: the local GVD of the window around the start (every disk of the view in
 * its free-space test, as in every plan), linked to exits (roadmap nodes inside the
 * window whose next hop leaves it, each with its cost-to-go), Dijkstra to the best exit,
 * Algorithm 1 and tightening up to the exit's next hop; beyond it the roadmap route,
 * shortened by the farthest visible point along it in the static layer. */
static nspp_status splice(nspp_planner *p, const nspp_view *view, nspp_gvd_space *space, nspp_point start,
                          nspp_point goal, nspp_path *out)
{
    nspp_rect w = p->map->bounds;
    {
        const float g = p->def.window_px;
        if ((float)start.x - g > (float)w.x0)
            w.x0 = (int32_t)((float)start.x - g);
        if ((float)start.x + g < (float)w.x1)
            w.x1 = (int32_t)((float)start.x + g);
        if ((float)start.y - g > (float)w.y0)
            w.y0 = (int32_t)((float)start.y - g);
        if ((float)start.y + g < (float)w.y1)
            w.y1 = (int32_t)((float)start.y + g);
    }
    const nspp_rect *mb = &p->map->bounds;
    if (w.x0 == mb->x0 && w.x1 == mb->x1 && w.y0 == mb->y0 && w.y1 == mb->y1)
        return finish(p, NSPP_ERR_NO_PATH, out); /* the window is the floor: the paper's way (caller) */
    p->wbox = w;
    const int b0 = nspp_roadmap_bucket(&p->rm, (nspp_point){w.x0, w.y0}),
              b1 = nspp_roadmap_bucket(&p->rm, (nspp_point){w.x1, w.y1});
    const int bx0 = b0 % NSPP_ROADMAP_BUCKETS, bx1 = b1 % NSPP_ROADMAP_BUCKETS;
    const int by0 = b0 / NSPP_ROADMAP_BUCKETS, by1 = b1 / NSPP_ROADMAP_BUCKETS;
    /* The static sites in the window, from its buckets (bucket order; past the capacity
     * only counted). */
    int m = 0;
    const nspp_point *ss = static_sites(p);
    const nspp_graph_index *so = static_order(p), *sb = static_bucket(p);
    for (int by = by0; by <= by1; by++)
        for (int k = (int)sb[by * NSPP_ROADMAP_BUCKETS + bx0]; k < (int)sb[by * NSPP_ROADMAP_BUCKETS + bx1 + 1]; k++) {
            const nspp_point q = ss[so[k]];
            if (!in_box(&w, q))
                continue;
            if (m < NSPP_MAX_WINDOW_SITES)
                p->wsites[m] = q;
            m++;
        }
    const float radius = p->def.attach_radius_px > 0.0f ? p->def.attach_radius_px : 6.0f * p->def.radius_px;
    /* The static layer alone, for the cost-to-go and the route beyond the window. */
    /* Its segments end at the goal or at roadmap nodes, never start at the goal: the goal
     * as start too costs no exact clearance (a point outside the grid would). */
    nspp_gvd_space st_space;
    nspp_gvd_space_init(&st_space, p->map, &p->grid, NULL, 0, p->clear_px, goal, goal);
    nspp_status st = NSPP_OK;
    if (!p->rm_goal.valid || p->rm_goal.goal.x != goal.x || p->rm_goal.goal.y != goal.y) {
        /* The diagram is built below: its scratch is idle until then (planner.h). */
        nspp_graph_index *work =
            NSPP_PLANNER_GOAL_IN_VORONOI ? (nspp_graph_index *)nspp_voronoi_scratch(&p->vd) : p->rm_work;
        st = nspp_roadmap_goal_set(&p->rm, &p->rm_goal, &st_space, goal, radius, work);
        if (st != NSPP_OK)
            return finish(p, st, out);
    }
    p->stats.spliced = true;
    p->stats.windowed = true;

    /* Step 3-4 in the window around the start. */
    int n = m;
    st = nspp_gvd_sites_disks(view->disks, view->n_disks, p->clear_px, p->def.disk_sites, w, p->wsites,
                              NSPP_MAX_WINDOW_SITES, &n);
    const int need = n + (p->def.own_site ? 1 : 0);
    if (st == NSPP_ERR_CAPACITY || need > NSPP_MAX_WINDOW_SITES)
        return finish(p, cap_fail(p, NSPP_LIMIT_WINDOW_SITES, need), out);
    if (st != NSPP_OK)
        return finish(p, st, out);
    int own = -1;
    if (p->def.own_site) {
        own = n;
        p->wsites[n++] = start;
    }
    p->n_sites = n;
    p->stats.n_sites = n;
    phase(p, NSPP_PHASE_VORONOI);
    st = nspp_voronoi_build(&p->vd, p->wsites, n, w);
    if (st != NSPP_OK)
        return finish(p, st, out);
    p->stats.n_vertices = p->vd.n_vertices;
    p->stats.n_edges = p->vd.n_edges;

    /* Step 5. */
    phase(p, NSPP_PHASE_PRUNE);
    const nspp_diagram dg = diagram_of(p);
    st = prune(p, space, &dg);
    if (st != NSPP_OK)
        return finish(p, st, out);

    /* Step 6: the start attaches as in every plan; the exits stand for the goal. */
    phase(p, NSPP_PHASE_ATTACH);
    const int nv = p->vd.n_vertices;
    p->start_node = p->graph.n_nodes;
    (void)nspp_graph_add_node(&p->graph, start); /* room reserved by nspp_gvd_build */
    const int start_site = own >= 0 ? p->vd.site_rep[own] : p->vd.site_rep[nearest_site(p->wsites, n, start)];
    int na = 0;
    st = nspp_gvd_attach(&p->graph, space, &dg, p->nav, p->scratch, p->start_node, start_site, false, radius,
                         NSPP_MAX_ATTACH, &na);
    p->stats.n_attach_start = na;
    if (st == NSPP_ERR_CAPACITY) {
        const bool links = p->graph.n_links >= NSPP_GRAPH_MAX_LINKS;
        st = cap_fail(p, links ? NSPP_LIMIT_GRAPH_LINKS : NSPP_LIMIT_ATTACH, (links ? p->graph.n_links : NSPP_MAX_ATTACH) + 1);
    }
    if (st != NSPP_OK) {
        p->stats.n_tests = space->n_tests + st_space.n_tests;
        return finish(p, st, out);
    }
    /* Exit candidates, lowest cost-to-go first (insertion into a short sorted list). */
    int nc = 0;
    for (int by = by0; by <= by1; by++)
    for (int r = (int)p->rm.bucket[by * NSPP_ROADMAP_BUCKETS + bx0];
         r < (int)p->rm.bucket[by * NSPP_ROADMAP_BUCKETS + bx1 + 1]; r++) {
        const float c = p->rm_goal.cost[r];
        if (!(c < INFINITY) || !in_box(&w, p->rm.pt[r]))
            continue;
        const nspp_graph_index nx = p->rm_goal.next[r];
        if (in_box(&w, nx == NSPP_GRAPH_NONE ? goal : p->rm.pt[nx]))
            continue;
        if (nc == NSPP_ROADMAP_EXITS && !(c < p->exit_cost[nc - 1]))
            continue;
        int k = nc < NSPP_ROADMAP_EXITS ? nc++ : nc - 1;
        for (; k > 0 && c < p->exit_cost[k - 1]; k--) {
            p->exit_cost[k] = p->exit_cost[k - 1];
            p->exit_rm[k] = p->exit_rm[k - 1];
        }
        p->exit_cost[k] = c;
        p->exit_rm[k] = (nspp_graph_index)r;
    }
    /* Each candidate whose next hop is free in this view becomes a node linked to the
     * navigation points near it that see it; the others are dropped. */
    const int first_exit = p->graph.n_nodes;
    int ne = 0;
    for (int k = 0; k < nc; k++) {
        const nspp_graph_index r = p->exit_rm[k];
        const nspp_point rp = p->rm.pt[r];
        const nspp_graph_index nx = p->rm_goal.next[r];
        if (!nspp_gvd_segment_free(space, rp, clip_to_box(&w, rp, nx == NSPP_GRAPH_NONE ? goal : p->rm.pt[nx])))
            continue;
        const int node = p->graph.n_nodes;
        if (nspp_graph_add_node(&p->graph, rp) != NSPP_OK)
            return finish(p, cap_fail(p, NSPP_LIMIT_GRAPH_NODES, node + 1), out);
        int links = 0;
        for (int u = 0; u < nv; u++) {
            if (!((p->nav[u >> 5] >> (u & 31)) & 1u))
                continue;
            const float dx = (float)(p->graph.pt[u].x - rp.x), dy = (float)(p->graph.pt[u].y - rp.y);
            if (dx * dx + dy * dy > radius * radius || !nspp_gvd_segment_free(space, p->graph.pt[u], rp))
                continue;
            if (nspp_graph_add_link(&p->graph, u, node) != NSPP_OK)
                return finish(p, cap_fail(p, NSPP_LIMIT_GRAPH_LINKS, p->graph.n_links + 1), out);
            links++;
        }
        if (links == 0) { /* nothing in the window sees it: not an exit */
            p->graph.n_nodes--;
            continue;
        }
        p->exit_cost[ne] = p->exit_cost[k];
        p->exit_rm[ne] = r;
        ne++;
    }
    p->stats.n_exits = ne;

    /* Step 7: Dijkstra to the best exit: route length + cost-to-go. */
    phase(p, NSPP_PHASE_DIJKSTRA);
    int nr = 0;
    float total = 0.0f;
    st = nspp_graph_shortest_path_exits(&p->graph, p->start_node, first_exit, ne, p->exit_cost, p->route,
                                        NSPP_GRAPH_MAX_NODES - 1, &nr, &total);
    p->stats.n_tests = space->n_tests + st_space.n_tests;
    if (st != NSPP_OK)
        return finish(p, st, out);
    const nspp_graph_index r_exit = p->exit_rm[(int)p->route[nr - 1] - first_exit];
    const nspp_graph_index q_node = p->rm_goal.next[r_exit];
    const nspp_point q = q_node == NSPP_GRAPH_NONE ? goal : p->rm.pt[q_node];
    /* The exit's next hop ends the local part (its segment was tested in this view). */
    if (nspp_graph_add_node(&p->graph, q) != NSPP_OK)
        return finish(p, cap_fail(p, NSPP_LIMIT_GRAPH_NODES, p->graph.n_nodes + 1), out);
    p->route[nr++] = (nspp_graph_index)(p->graph.n_nodes - 1);
    p->n_route = nr;
    p->stats.n_route = nr;
    p->stats.route_len_px = total;

    /* Step 8: Algorithm 1 and tightening on the local part, in this view. */
    phase(p, NSPP_PHASE_SHORTCUT);
    int np = 0;
    st = nspp_shortcut_path(p->graph.pt, p->route, nr, nspp_gvd_segment_free_cb, space, out->p, NSPP_MAX_PATH, &np);
    if (st == NSPP_ERR_CAPACITY)
        st = cap_fail(p, NSPP_LIMIT_PATH, NSPP_MAX_PATH + 1);
    if (st != NSPP_OK)
        return finish(p, st, out);
    out->n = np;
    nspp_shortcut_tighten(out->p, &out->n, NSPP_MAX_PATH, nspp_gvd_segment_free_cb, space, NSPP_PLANNER_TIGHTEN_PASSES,
                          NSPP_PLANNER_TIGHTEN_STEPS);
    /* Beyond the window: the roadmap route from q, whose steps are straight jumps free in
     * the static layer (the any-angle cost-to-go, roadmap.h). */
    for (nspp_graph_index cur = q_node; cur != NSPP_GRAPH_NONE; cur = p->rm_goal.next[cur]) {
        if (out->n >= NSPP_MAX_PATH)
            return finish(p, cap_fail(p, NSPP_LIMIT_PATH, NSPP_MAX_PATH + 1), out);
        const nspp_graph_index nx = p->rm_goal.next[cur];
        out->p[out->n++] = nx == NSPP_GRAPH_NONE ? goal : p->rm.pt[nx];
    }
    if (view->prev != NULL) {
        nspp_path cand; /* filled by revalidate_prev when it returns > 0 */
        if (revalidate_prev(space, view->prev, start, goal, &cand) > 0 &&
            path_length(cand.p, cand.n) <= path_length(out->p, out->n) + p->def.hysteresis_px) {
            *out = cand;
            p->stats.kept_prev = true;
        }
    }
    p->stats.n_tests = space->n_tests + st_space.n_tests;
    return finish(p, NSPP_OK, out);
}
#endif /* NSPP_ROADMAP_MAX_NODES > 0 */

const nspp_planner_stats *nspp_planner_stats_get(const nspp_planner *p)
{
    NSPP_ASSERT(p != NULL);
    return &p->stats;
}

const nspp_graph *nspp_planner_gvd(const nspp_planner *p)
{
    NSPP_ASSERT(p != NULL);
    return &p->graph;
}

bool nspp_planner_is_nav(const nspp_planner *p, int i)
{
    NSPP_ASSERT(p != NULL);
    if (i < 0 || i >= p->stats.n_vertices)
        return false;
    return ((p->nav[i >> 5] >> (i & 31)) & 1u) != 0;
}

const nspp_graph_index *nspp_planner_route(const nspp_planner *p, int *n)
{
    NSPP_ASSERT(p != NULL && n != NULL);
    *n = p->n_route;
    return p->route;
}

const nspp_capacity_info *nspp_planner_capacity(const nspp_planner *p)
{
    NSPP_ASSERT(p != NULL);
    return &p->cap;
}

const nspp_grid *nspp_planner_grid(const nspp_planner *p)
{
    NSPP_ASSERT(p != NULL);
    return &p->grid;
}

/* ------------------------------------------------------------------ compiled floor */

#if NSPP_PLANNER_FLOOR
/* docs/scale.md#the-compiled-floor: header offsets, then the grid's static words, the
 * sites (int32 x, y), the bucket index and the bucket order (graph ids), zero padding to
 * 4 bytes and the CRC-32 of everything before it. */
enum {
    F_MAGIC = 0, F_VERSION = 4, F_INDEX = 6, F_BUCKETS = 7, F_TOTAL = 8, F_SITES = 12, F_RADIUS = 16, F_MARGIN = 20,
    F_CELL = 24, F_BOUNDS = 28, F_MAP_KEY = 44, F_GRID_W = 48, F_GRID_H = 52, F_WORDS = 56, F_RESERVED = 60
};
NSPP_STATIC_ASSERT(F_RESERVED + 4 == NSPP_FLOOR_BLOB_HEADER, "floor header layout");
#define FLOOR_NB (NSPP_ROADMAP_BUCKETS * NSPP_ROADMAP_BUCKETS + 1)
#define FLOOR_IDX ((uint64_t)sizeof(nspp_graph_index))
static const uint8_t FLOOR_MAGIC[4] = {'N', 'S', 'F', 'L'};

/* Blob bytes of n sites over w words (0 past 32 bits). */
static size_t floor_bytes(uint32_t n, uint32_t words)
{
    const uint64_t b = (uint64_t)NSPP_FLOOR_BLOB_HEADER + 4u * (uint64_t)words + 8u * (uint64_t)n +
                       FLOOR_IDX * ((uint64_t)FLOOR_NB + (uint64_t)n);
    const uint64_t t = ((b + 3u) & ~(uint64_t)3u) + 4u;
    return t > 0xFFFFFFF0u ? 0 : (size_t)t;
}

/* init with def->floor (after the def checks and the fields every init sets): the
 * checks a compiled roadmap gets, the grid and the sites as views of the floor, then its
 * roadmap, compiled (def->roadmap, the same checks as in init) or built from its sites.
 * Nothing is rasterised and no site is placed. */
static nspp_status floor_init(nspp_planner *p, const nspp_planner_def *def, const nspp_map *map)
{
    const nspp_floor *f = def->floor;
    if (!(def->window_px > 0.0f))
        return NSPP_ERR_INVALID; /* the static layer of a windowed planner only */
    const nspp_rect b = map->bounds;
    const float diam = 2.0f * def->radius_px;
    const float edge_sp = def->edge_spacing_px > 0.0f ? def->edge_spacing_px : diam;
    const float bound_sp = def->boundary_spacing_px > 0.0f ? def->boundary_spacing_px : 2.0f * diam;
    const uint32_t key = nspp_roadmap_map_key(map, edge_sp, bound_sp);
    if (f->words == NULL || f->site == NULL || f->radius_px != def->radius_px || f->margin_px != def->margin_px ||
        f->cell_px != def->cell_px || f->map_key != key || f->bounds.x0 != b.x0 || f->bounds.y0 != b.y0 ||
        f->bounds.x1 != b.x1 || f->bounds.y1 != b.y1)
        return NSPP_ERR_CONFIG;
    nspp_status st = nspp_grid_view(&p->grid, b, def->cell_px, f->words, f->n_words);
    if (st == NSPP_ERR_CAPACITY)
        return cap_fail(p, NSPP_LIMIT_GRID_CELLS, p->grid.w > INT32_MAX / p->grid.h ? INT32_MAX : p->grid.w * p->grid.h);
    if (st != NSPP_OK)
        return st;
    if (p->grid.w != f->grid_w || p->grid.h != f->grid_h)
        return NSPP_ERR_CONFIG;
    p->n_static_sites = f->n_sites;
    p->n_sites = f->n_sites;
    p->stats.n_static_sites = f->n_sites;
    p->rm = (nspp_roadmap){0};
    p->rm_goal.valid = false;
    st = static_roadmap(p, def, map, f->site, f->n_sites, key);
    if (st != NSPP_OK)
        return st;
    p->stats.n_roadmap_nodes = p->rm.n_nodes;
    /* The floor's bucket index is the roadmap's buckets' (same bounds, same count). */
    return p->rm.bucket_w == (b.x1 - b.x0) / NSPP_ROADMAP_BUCKETS + 1 &&
                   p->rm.bucket_h == (b.y1 - b.y0) / NSPP_ROADMAP_BUCKETS + 1
               ? NSPP_OK
               : NSPP_ERR_CONFIG;
}

nspp_status nspp_planner_floor_save(const nspp_planner *p, uint8_t *buf, size_t cap, size_t *len)
{
    NSPP_ASSERT(p != NULL && len != NULL && (buf != NULL || cap == 0));
    int32_t words = 0;
    const uint32_t *gw = nspp_grid_static_words(&p->grid, &words);
    const int n = p->n_static_sites;
    const size_t total = floor_bytes((uint32_t)n, (uint32_t)words);
    *len = total;
    if (!(p->def.window_px > 0.0f) || p->rm.pt == NULL || (uint64_t)n >= (uint64_t)NSPP_GRAPH_NONE)
        return NSPP_ERR_INVALID; /* no window: no bucket index */
    if (total == 0 || cap < total)
        return NSPP_ERR_CAPACITY;
    const nspp_point *ss = static_sites(p);
    const nspp_graph_index *so = static_order(p), *sb = static_bucket(p);
    for (size_t k = 0; k < total; k++)
        buf[k] = 0;
    for (int k = 0; k < 4; k++)
        buf[F_MAGIC + k] = FLOOR_MAGIC[k];
    buf[F_VERSION] = (uint8_t)NSPP_FLOOR_BLOB_VERSION;
    buf[F_INDEX] = (uint8_t)FLOOR_IDX;
    buf[F_BUCKETS] = (uint8_t)NSPP_ROADMAP_BUCKETS;
    nspp_le32_put(buf + F_TOTAL, (uint32_t)total);
    nspp_le32_put(buf + F_SITES, (uint32_t)n);
    nspp_le32_put(buf + F_RADIUS, nspp_f32_bits(p->def.radius_px));
    nspp_le32_put(buf + F_MARGIN, nspp_f32_bits(p->def.margin_px));
    nspp_le32_put(buf + F_CELL, (uint32_t)p->def.cell_px);
    const nspp_rect b = p->rm.bounds; /* the map's, as the roadmap records them */
    nspp_le32_put(buf + F_BOUNDS, (uint32_t)b.x0);
    nspp_le32_put(buf + F_BOUNDS + 4, (uint32_t)b.y0);
    nspp_le32_put(buf + F_BOUNDS + 8, (uint32_t)b.x1);
    nspp_le32_put(buf + F_BOUNDS + 12, (uint32_t)b.y1);
    nspp_le32_put(buf + F_MAP_KEY, p->rm.map_key);
    nspp_le32_put(buf + F_GRID_W, (uint32_t)p->grid.w);
    nspp_le32_put(buf + F_GRID_H, (uint32_t)p->grid.h);
    nspp_le32_put(buf + F_WORDS, (uint32_t)words);
    uint8_t *w = buf + NSPP_FLOOR_BLOB_HEADER;
    for (int32_t i = 0; i < words; i++, w += 4)
        nspp_le32_put(w, gw[i]);
    for (int i = 0; i < n; i++, w += 8) {
        nspp_le32_put(w, (uint32_t)ss[i].x);
        nspp_le32_put(w + 4, (uint32_t)ss[i].y);
    }
    for (int k = 0; k < FLOOR_NB; k++, w += FLOOR_IDX)
        for (uint64_t j = 0; j < FLOOR_IDX; j++)
            w[j] = (uint8_t)((uint32_t)sb[k] >> (8 * j));
    for (int i = 0; i < n; i++, w += FLOOR_IDX)
        for (uint64_t j = 0; j < FLOOR_IDX; j++)
            w[j] = (uint8_t)((uint32_t)so[i] >> (8 * j));
    nspp_le32_put(buf + total - 4, nspp_roadmap_crc32(buf, total - 4));
    return NSPP_OK;
}

nspp_status nspp_planner_floor_view(const nspp_planner *p, nspp_floor *f)
{
    NSPP_ASSERT(p != NULL && f != NULL);
    *f = (nspp_floor){0};
    if (!(p->def.window_px > 0.0f) || p->rm.pt == NULL || (uint64_t)p->n_static_sites >= (uint64_t)NSPP_GRAPH_NONE)
        return NSPP_ERR_INVALID; /* no window: no bucket index */
    f->words = nspp_grid_static_words(&p->grid, &f->n_words);
    f->site = static_sites(p);
    f->order = static_order(p);
    f->bucket = static_bucket(p);
    f->n_sites = p->n_static_sites;
    f->radius_px = p->def.radius_px;
    f->margin_px = p->def.margin_px;
    f->cell_px = p->def.cell_px;
    f->bounds = p->rm.bounds; /* the map's, as the roadmap records them */
    f->map_key = p->rm.map_key;
    f->grid_w = p->grid.w;
    f->grid_h = p->grid.h;
    return NSPP_OK;
}

static nspp_status floor_fail(nspp_floor *f, nspp_status st)
{
    *f = (nspp_floor){0};
    return st;
}

nspp_status nspp_floor_load(nspp_floor *f, const uint8_t *buf, size_t len)
{
    NSPP_ASSERT(f != NULL && (buf != NULL || len == 0));
    *f = (nspp_floor){0};
    if (len < (size_t)NSPP_FLOOR_BLOB_HEADER + 4u)
        return NSPP_ERR_INVALID;
    for (int k = 0; k < 4; k++)
        if (buf[F_MAGIC + k] != FLOOR_MAGIC[k])
            return NSPP_ERR_INVALID;
    if (nspp_le32_get(buf + F_TOTAL) != len || (len & 3u) != 0 || nspp_le32_get(buf + len - 4) != nspp_roadmap_crc32(buf, len - 4))
        return NSPP_ERR_INVALID;
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
    return NSPP_ERR_CONFIG; /* read in place: little-endian hosts only */
#endif
    if ((uint32_t)buf[F_VERSION] + ((uint32_t)buf[F_VERSION + 1] << 8) != NSPP_FLOOR_BLOB_VERSION ||
        buf[F_INDEX] != FLOOR_IDX || buf[F_BUCKETS] != NSPP_ROADMAP_BUCKETS)
        return NSPP_ERR_CONFIG;
    if (((uintptr_t)buf & 3u) != 0)
        return NSPP_ERR_INVALID;
    const uint32_t n = nspp_le32_get(buf + F_SITES), words = nspp_le32_get(buf + F_WORDS);
    if (n >= (uint32_t)NSPP_GRAPH_NONE || floor_bytes(n, words) != len)
        return NSPP_ERR_INVALID;
    const nspp_rect b = {(int32_t)nspp_le32_get(buf + F_BOUNDS), (int32_t)nspp_le32_get(buf + F_BOUNDS + 4),
                         (int32_t)nspp_le32_get(buf + F_BOUNDS + 8), (int32_t)nspp_le32_get(buf + F_BOUNDS + 12)};
    const int32_t lim = 1 << 30;
    f->cell_px = (int32_t)nspp_le32_get(buf + F_CELL);
    f->grid_w = (int32_t)nspp_le32_get(buf + F_GRID_W);
    f->grid_h = (int32_t)nspp_le32_get(buf + F_GRID_H);
    if (b.x0 <= -lim || b.y0 <= -lim || b.x1 >= lim || b.y1 >= lim || b.x0 >= b.x1 || b.y0 >= b.y1 ||
        f->cell_px < 1 || f->cell_px > lim)
        return floor_fail(f, NSPP_ERR_INVALID);
    /* Widths below 2^31 and cells up to 2^30: the sums fit 32 bits (no 64-bit division). */
    const uint32_t uc = (uint32_t)f->cell_px;
    if ((uint32_t)f->grid_w != ((uint32_t)(b.x1 - b.x0) + uc - 1u) / uc ||
        (uint32_t)f->grid_h != ((uint32_t)(b.y1 - b.y0) + uc - 1u) / uc ||
        (uint64_t)words != ((uint64_t)(uint32_t)f->grid_w * (uint32_t)f->grid_h + 31u) / 32u)
        return floor_fail(f, NSPP_ERR_INVALID);
    f->n_sites = (int)n;
    f->n_words = (int32_t)words;
    f->bounds = b;
    f->radius_px = nspp_bits_f32(nspp_le32_get(buf + F_RADIUS));
    f->margin_px = nspp_bits_f32(nspp_le32_get(buf + F_MARGIN));
    f->map_key = nspp_le32_get(buf + F_MAP_KEY);
    if (!(f->radius_px > 0.0f) || !(f->margin_px >= 0.0f) || !isfinite(f->radius_px) || !isfinite(f->margin_px))
        return floor_fail(f, NSPP_ERR_INVALID);
    const uint8_t *r = buf + NSPP_FLOOR_BLOB_HEADER;
    f->words = (const uint32_t *)(const void *)r; /* in place: the format is the host's layout */
    r += 4u * words;
    f->site = (const nspp_point *)(const void *)r;
    r += 8u * n;
    f->bucket = (const nspp_graph_index *)(const void *)r;
    r += FLOOR_IDX * FLOOR_NB;
    f->order = (const nspp_graph_index *)(const void *)r;
    if (f->bucket[0] != 0 || f->bucket[FLOOR_NB - 1] != n)
        return floor_fail(f, NSPP_ERR_INVALID);
    for (int k = 0; k + 1 < FLOOR_NB; k++)
        if (f->bucket[k + 1] < f->bucket[k])
            return floor_fail(f, NSPP_ERR_INVALID);
    for (uint32_t i = 0; i < n; i++) {
        const nspp_point q = f->site[i];
        if (f->order[i] >= n || q.x < b.x0 || q.x > b.x1 || q.y < b.y0 || q.y > b.y1)
            return floor_fail(f, NSPP_ERR_INVALID);
    }
    return NSPP_OK;
}
#endif /* NSPP_PLANNER_FLOOR */
