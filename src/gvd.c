#include <math.h>

#include <nspp/geom.h>
#include <nspp/gvd.h>

#include "nspp_math.h"

/* Exact clearances are float; accept this much round-off below the required value. */
#define CLEAR_EPS_PX 1e-3f


nspp_point nspp_gvd_round(nspp_vec v)
{
    nspp_point p = {nspp_roundi(v.x), nspp_roundi(v.y)};
    return p;
}

static bool same_point(nspp_point a, nspp_point b)
{
    return a.x == b.x && a.y == b.y;
}

/* ------------------------------------------------------------------ exact static distances */

static float boundary_clearance(const nspp_map *map, nspp_vec p)
{
    const nspp_rect r = map->bounds;
    if (map->shape == NSPP_WORLD_CIRCLE) {
        const float cx = 0.5f * (float)(r.x0 + r.x1), cy = 0.5f * (float)(r.y0 + r.y1);
        const float w = (float)(r.x1 - r.x0), h = (float)(r.y1 - r.y0);
        const float R = 0.5f * (w < h ? w : h);
        return R - sqrtf((p.x - cx) * (p.x - cx) + (p.y - cy) * (p.y - cy));
    }
    float d = p.x - (float)r.x0;
    d = nspp_minf(d, (float)r.x1 - p.x);
    d = nspp_minf(d, p.y - (float)r.y0);
    d = nspp_minf(d, (float)r.y1 - p.y);
    return d;
}

float nspp_gvd_static_clearance(const nspp_map *map, nspp_vec p)
{
    NSPP_ASSERT(map != NULL);
    float best = boundary_clearance(map, p);
    for (int i = 0; i < map->n_obstacles; i++) {
        const float d = nspp_geom_dist_point_polygon(p, map->obstacles[i].v, map->obstacles[i].n);
        if (d < best)
            best = d;
    }
    return best;
}

float nspp_gvd_segment_static_clearance(const nspp_map *map, nspp_vec a, nspp_vec b)
{
    NSPP_ASSERT(map != NULL);
    /* Distance to the boundary from inside is concave along a segment (min of linear
     * functions, or R - |p - c|): its minimum is at an endpoint. */
    float best = nspp_minf(boundary_clearance(map, a), boundary_clearance(map, b));
    if (best <= 0.0f)
        return best;
    const float lo_x = nspp_minf(a.x, b.x), hi_x = nspp_maxf(a.x, b.x);
    const float lo_y = nspp_minf(a.y, b.y), hi_y = nspp_maxf(a.y, b.y);
    for (int i = 0; i < map->n_obstacles; i++) {
        const nspp_point *v = map->obstacles[i].v;
        const int n = map->obstacles[i].n;
        /* Bounding-box prefilter: skip polygons farther than the best so far. */
        int32_t bx0 = v[0].x, bx1 = v[0].x, by0 = v[0].y, by1 = v[0].y;
        for (int k = 1; k < n; k++) {
            bx0 = v[k].x < bx0 ? v[k].x : bx0;
            bx1 = v[k].x > bx1 ? v[k].x : bx1;
            by0 = v[k].y < by0 ? v[k].y : by0;
            by1 = v[k].y > by1 ? v[k].y : by1;
        }
        if ((float)bx0 - hi_x >= best || lo_x - (float)bx1 >= best || (float)by0 - hi_y >= best ||
            lo_y - (float)by1 >= best)
            continue;
        /* A segment inside the polygon touches no edge: test one endpoint. */
        if (nspp_geom_point_in_polygon_f(v, n, a))
            return 0.0f;
        for (int k = 0, j = n - 1; k < n; j = k++) {
            const float d = nspp_geom_dist_segment_segment(a, b, nspp_vec_of(v[j]), nspp_vec_of(v[k]));
            if (d < best)
                best = d;
        }
        if (best <= 0.0f)
            return 0.0f;
    }
    return best;
}

/* ------------------------------------------------------------------ free space */

void nspp_gvd_space_init(nspp_gvd_space *s, const nspp_map *map, const nspp_grid *grid, const nspp_disk *disks,
                     int n_disks, float clear_px, nspp_point start, nspp_point goal)
{
    NSPP_ASSERT(s != NULL && map != NULL && grid != NULL);
    NSPP_ASSERT(disks != NULL || n_disks == 0);
    NSPP_ASSERT(n_disks >= 0 && n_disks <= NSPP_MAX_DISKS);
    s->map = map;
    s->grid = grid;
    s->disks = disks;
    s->n_disks = n_disks;
    s->clear_px = clear_px;
    s->start = start;
    s->goal = goal;
    /* Slack when any cell the closed point touches is blocked (a point on a cell edge or
     * corner touches the neighbours in the closed supercover of segment_free, so a free
     * own cell is not enough: a robot stopped at (684, 588) beside a blocked cell got
     * NO_PATH for ever). */
    s->start_slack = !nspp_grid_segment_free(grid, start, start);
    s->goal_slack = !nspp_grid_segment_free(grid, goal, goal);
    s->start_clear_px = clear_px;
    if (s->start_slack) {
        const float c = nspp_gvd_static_clearance(map, nspp_vec_of(start));
        s->start_clear_px = c < clear_px ? c : clear_px;
    }
    s->start_inside = 0;
    for (int w = 0; w < (NSPP_MAX_DISKS + 31) / 32; w++)
        s->inside_bits[w] = 0;
    const nspp_vec sv = nspp_vec_of(start);
    for (int k = 0; k < n_disks; k++) {
        const float R = disks[k].r + clear_px;
        const nspp_vec c = disks[k].c;
        s->disk_r[k] = R;
        s->disk_box[k][0] = c.x - R;
        s->disk_box[k][1] = c.x + R;
        s->disk_box[k][2] = c.y - R;
        s->disk_box[k][3] = c.y + R;
        const float dx = sv.x - c.x, dy = sv.y - c.y;
        if (dx * dx + dy * dy < R * R) {
            s->inside_bits[k / 32] |= (uint32_t)1 << (k % 32);
            s->start_inside++;
        }
    }
    s->n_tests = 0;
    s->narrow_gaps = false;
#if NSPP_GVD_NARROW_GAPS /* else never read */
    s->narrow_any = false;
    s->narrow_box[0] = s->narrow_box[2] = 0.0f;
    s->narrow_box[1] = s->narrow_box[3] = -1.0f;
#endif
}

#if NSPP_GVD_NARROW_GAPS
/* docs/paper.md#narrow-gaps: a segment the grid rejects near a narrow piece the GVD kept
 * is free when it is exactly clear of the static obstacles (the disks were tested). */
static bool narrow_free(const nspp_gvd_space *s, nspp_vec av, nspp_vec bv)
{
    if (!s->narrow_any)
        return false;
    const float *w = s->narrow_box;
    if (nspp_maxf(av.x, bv.x) < w[0] || nspp_minf(av.x, bv.x) > w[1] || nspp_maxf(av.y, bv.y) < w[2] ||
        nspp_minf(av.y, bv.y) > w[3])
        return false;
    return nspp_gvd_segment_static_clearance(s->map, av, bv) >= s->clear_px - CLEAR_EPS_PX;
}
#else
static bool narrow_free(const nspp_gvd_space *s, nspp_vec av, nspp_vec bv)
{
    (void)s;
    (void)av;
    (void)bv;
    return false;
}
#endif

bool nspp_gvd_segment_free(nspp_gvd_space *s, nspp_point a, nspp_point b)
{
    NSPP_ASSERT(s != NULL);
    s->n_tests++;
    const nspp_vec av = nspp_vec_of(a), bv = nspp_vec_of(b);
    const float lo_x = nspp_minf(av.x, bv.x), hi_x = nspp_maxf(av.x, bv.x);
    const float lo_y = nspp_minf(av.y, bv.y), hi_y = nspp_maxf(av.y, bv.y);
    const bool from_start = same_point(a, s->start);
    /* One pointer walks the boxes (most disks fail the first comparison: the loop is
     * that comparison and the step). */
    float(*const box0)[4] = s->disk_box, (*const box_end)[4] = box0 + s->n_disks;
    float(*box)[4] = box0;
    if (box != box_end) {
        do {
            /* Bounding boxes apart: the disk cannot reach the segment. */
            if ((*box)[1] <= lo_x || (*box)[0] >= hi_x || (*box)[3] <= lo_y || (*box)[2] >= hi_y)
                continue;
            const int k = (int)(box - box0);
            const nspp_disk *d = &s->disks[k]; /* read in place: no copy per disk */
            const float R = s->disk_r[k];
            if (nspp_geom_dist_point_segment(d->c, av, bv) >= R)
                continue;
            /* Escape: leaving a disk the start is inside, the distance to its centre
             * must not decrease, i.e. (b - a) . (a - c) >= 0 (convex along the segment). */
            if (from_start && s->start_inside > 0 && ((s->inside_bits[k / 32] >> (k % 32)) & 1u) != 0) {
                const float dot = (bv.x - av.x) * (av.x - d->c.x) + (bv.y - av.y) * (av.y - d->c.y);
                if (dot >= 0.0f)
                    continue;
            }
            return false;
        } while (++box != box_end);
    }
    /* Grid slack at an endpoint: check the whole segment exactly. */
    const bool start_end = s->start_slack && (from_start || same_point(b, s->start));
    const bool goal_end = s->goal_slack && (same_point(a, s->goal) || same_point(b, s->goal));
    if (start_end || goal_end) {
        const float need = (start_end ? s->start_clear_px : s->clear_px) - CLEAR_EPS_PX;
        return nspp_gvd_segment_static_clearance(s->map, av, bv) >= need;
    }
    return nspp_grid_segment_free(s->grid, a, b) || (NSPP_GVD_NARROW_GAPS && s->narrow_any && narrow_free(s, av, bv));
}

bool nspp_gvd_segment_free_cb(void *space, nspp_point a, nspp_point b)
{
    return nspp_gvd_segment_free((nspp_gvd_space *)space, a, b);
}

/* ------------------------------------------------------------------ sites */

/* Sites past the capacity are counted so the caller learns how many were needed, up to
 * SITES_COUNTABLE per edge or circle and about SITES_COUNTED_MAX in all; beyond, the count
 * is INT32_MAX (more than can be counted) and the counting loops stay bounded. */
#define SITES_COUNTABLE 1048576.0f
#define SITES_COUNTED_MAX (1 << 24)

/* Append a site; past `max` only counted (the caller learns how many were needed).
 * *n == INT32_MAX means "more than can be counted" and stays so. */
static void push_site(nspp_point *sites, int max, int *n, nspp_vec v, nspp_rect bounds)
{
    /* Range-checked in float before rounding: |x| + |y| < 2^31 keeps each within int32,
     * and the bounds lie within NSPP_GEOM_MAX_COORD (2^30), so a point this far out (or
     * NaN) is outside them and dropped either way. */
    if (!(fabsf(v.x) + fabsf(v.y) < 2.0f * (float)NSPP_GEOM_MAX_COORD))
        return;
    const nspp_point p = nspp_gvd_round(v);
    if (p.x < bounds.x0 || p.x > bounds.x1 || p.y < bounds.y0 || p.y > bounds.y1)
        return; /* outside the diagram: dropped by design */
    if (*n < max)
        sites[*n] = p;
    *n += *n < INT32_MAX;
}

/* Equally spaced interior points of [a, b], at most `spacing` apart (ends excluded). */
static void push_segment(nspp_point *sites, int max, int *n, nspp_vec a, nspp_vec b, float spacing,
                         nspp_rect bounds)
{
    const float dx = b.x - a.x, dy = b.y - a.y;
    const float len = sqrtf(dx * dx + dy * dy);
    const float q = len / spacing - 1e-4f;
    /* parts - 1 = ceil(q) - 1 interior points, each counted: beyond SITES_COUNTABLE on
     * one edge (a spacing of 1e-9 px gives 1e11) or in all, "more than can be counted".
     * Decided in float, before the conversion, which would overflow. */
    if (!(q <= SITES_COUNTABLE) || *n > SITES_COUNTED_MAX) {
        *n = INT32_MAX; /* NaN cannot reach here: the spacings and dist_px are checked */
        return;
    }
    const int parts = (int)nspp_ceili(q);
    for (int j = 1; j < parts; j++) {
        const float t = (float)j / (float)parts;
        const nspp_vec p = {a.x + t * dx, a.y + t * dy};
        push_site(sites, max, n, p, bounds);
    }
}

/* k points equally spaced on the circle of radius R about (cx, cy), from angle 0
 * (the circular world's boundary sites and each disk's sites). */
static void push_ring(float cx, float cy, float R, int k, nspp_rect bounds, nspp_point *sites, int max, int *n)
{
    for (int j = 0; j < k; j++) {
        const float t = 2.0f * NSPP_PI * (float)j / (float)k;
        float sn, cs;
        nspp_sincosf(t, &sn, &cs);
        const nspp_vec p = {cx + R * cs, cy + R * sn};
        push_site(sites, max, n, p, bounds);
    }
}

static nspp_vec unit(float x, float y)
{
    const float l = sqrtf(x * x + y * y);
    nspp_vec u = {0.0f, 0.0f};
    if (l > 0.0f) {
        u.x = x / l;
        u.y = y / l;
    }
    return u;
}

static void polygon_sites(const nspp_polygon *poly, float dist, float spacing, nspp_rect bounds, nspp_point *sites,
                          int max, int *n)
{
    const nspp_point *v = poly->v;
    const int m = poly->n;
    /* Outward normal of edge (p -> q): right of the direction for a counter-clockwise
     * polygon (positive area), left for clockwise. */
    const float sgn = nspp_geom_polygon_area(v, m) > 0.0f ? 1.0f : -1.0f;
    for (int i = 0; i < m; i++) {
        const nspp_vec p = nspp_vec_of(v[(i + m - 1) % m]);
        const nspp_vec c = nspp_vec_of(v[i]);
        const nspp_vec q = nspp_vec_of(v[(i + 1) % m]);
        const nspp_vec e1 = unit(c.x - p.x, c.y - p.y), e2 = unit(q.x - c.x, q.y - c.y);
        const nspp_vec n1 = {sgn * e1.y, -sgn * e1.x}, n2 = {sgn * e2.y, -sgn * e2.x};
        /* Turn sign: > 0 means the boundary turns towards the interior (convex corner). */
        const float turn = sgn * (e1.x * e2.y - e1.y * e2.x);
        nspp_vec off;
        const nspp_vec bis = unit(n1.x + n2.x, n1.y + n2.y);
        if (turn > 0.0f && (bis.x != 0.0f || bis.y != 0.0f)) {
            /* Convex corner: the point of the rounded dilated corner on the bisector. */
            off.x = dist * bis.x;
            off.y = dist * bis.y;
        } else {
            /* Concave or flat corner: mitre point of the two offset edges, capped. */
            const float cosh = n1.x * bis.x + n1.y * bis.y; /* cos(half the normals' angle) */
            float l = cosh > (1.0f / 3.0f) ? dist / cosh : 3.0f * dist;
            if (bis.x == 0.0f && bis.y == 0.0f)
                l = 0.0f; /* needle: no direction, keep the vertex */
            off.x = l * bis.x;
            off.y = l * bis.y;
        }
        const nspp_vec s = {c.x + off.x, c.y + off.y};
        push_site(sites, max, n, s, bounds);
        /* Extra corners on the offset edge c -> q. */
        const nspp_vec a = {c.x + dist * n2.x, c.y + dist * n2.y};
        const nspp_vec b = {q.x + dist * n2.x, q.y + dist * n2.y};
        push_segment(sites, max, n, a, b, spacing, bounds);
    }
}

nspp_status nspp_gvd_sites_static(const nspp_map *map, float dist_px, float edge_spacing_px,
                                  float boundary_spacing_px, nspp_point *sites, int max, int *n)
{
    NSPP_ASSERT(map != NULL && sites != NULL && n != NULL);
    if (!(edge_spacing_px > 0.0f) || !(boundary_spacing_px > 0.0f) || !(dist_px >= 0.0f) || !isfinite(dist_px))
        return NSPP_ERR_INVALID;
    const nspp_rect r = map->bounds;
    nspp_status st;
    for (int i = 0; i < map->n_obstacles; i++) {
        const nspp_polygon *poly = &map->obstacles[i];
        st = nspp_geom_polygon_validate(poly->v, poly->n);
        if (st != NSPP_OK)
            return st == NSPP_ERR_CAPACITY ? NSPP_ERR_CAPACITY : NSPP_ERR_INVALID;
        polygon_sites(poly, dist_px, edge_spacing_px, r, sites, max, n);
    }
    if (map->shape == NSPP_WORLD_CIRCLE) {
        const float cx = 0.5f * (float)(r.x0 + r.x1), cy = 0.5f * (float)(r.y0 + r.y1);
        const float w = (float)(r.x1 - r.x0), h = (float)(r.y1 - r.y0);
        const float R = 0.5f * (w < h ? w : h) - dist_px;
        if (R > 0.0f) { /* else the robot does not fit: no boundary sites */
            /* k points, all inside the bounds, counted like an edge's (decided in float
             * before the conversion). */
            const float q = 2.0f * NSPP_PI * R / boundary_spacing_px;
            if (!(q <= SITES_COUNTABLE)) {
                *n = INT32_MAX;
                return NSPP_ERR_CAPACITY;
            }
            int k = (int)nspp_ceili(q);
            if (k < 3)
                k = 3;
            push_ring(cx, cy, R, k, r, sites, max, n);
        }
    } else {
        const nspp_vec c[4] = {{(float)r.x0 + dist_px, (float)r.y0 + dist_px},
                               {(float)r.x1 - dist_px, (float)r.y0 + dist_px},
                               {(float)r.x1 - dist_px, (float)r.y1 - dist_px},
                               {(float)r.x0 + dist_px, (float)r.y1 - dist_px}};
        for (int j = 0; j < 4 && c[0].x < c[2].x && c[0].y < c[2].y; j++) { /* else no boundary sites */
            push_site(sites, max, n, c[j], r);
            push_segment(sites, max, n, c[j], c[(j + 1) % 4], boundary_spacing_px, r);
        }
    }
    /* Sites past `max` were counted, not written. */
    return *n > max ? NSPP_ERR_CAPACITY : NSPP_OK;
}

nspp_status nspp_gvd_sites_disks(const nspp_disk *disks, int n_disks, float extra_px, int per_disk,
                                 nspp_rect bounds, nspp_point *sites, int max, int *n)
{
    NSPP_ASSERT((disks != NULL || n_disks == 0) && sites != NULL && n != NULL);
    if (per_disk < 0)
        return NSPP_ERR_INVALID;
    for (int k = 0; k < n_disks; k++) {
        const nspp_disk d = disks[k];
        if (!isfinite(d.c.x) || !isfinite(d.c.y) || !isfinite(d.r) || d.r < 0.0f)
            return NSPP_ERR_INVALID;
        push_ring(d.c.x, d.c.y, d.r + extra_px, per_disk, bounds, sites, max, n);
    }
    return *n > max ? NSPP_ERR_CAPACITY : NSPP_OK;
}

/* ------------------------------------------------------------------ GVD */

static bool bit_get(const uint32_t *b, int i)
{
    return ((b[i >> 5] >> (i & 31)) & 1u) != 0;
}

static void bit_set(uint32_t *b, int i)
{
    b[i >> 5] |= 1u << (i & 31);
}

static void bits_clear(uint32_t *b, int n)
{
    for (int w = 0; w < (n + 31) / 32; w++)
        b[w] = 0;
}

#if NSPP_GVD_NARROW_GAPS
/* docs/paper.md#narrow-gaps: a vertex in a blocked cell lives when a neighbouring cell is
 * free, on the rim of the dilated obstacles and not inside them (keeps the exact test rare),
 * and it is exactly clear of the static obstacles. */
static bool narrow_vertex(const nspp_gvd_space *s, nspp_point p)
{
    if (!s->narrow_gaps)
        return false;
    const int32_t c = s->grid->cell_px;
    const nspp_point nb[4] = {{p.x - c, p.y}, {p.x + c, p.y}, {p.x, p.y - c}, {p.x, p.y + c}};
    bool rim = false;
    for (int k = 0; k < 4 && !rim; k++)
        rim = nspp_grid_point_free(s->grid, nb[k]);
    return rim && nspp_gvd_static_clearance(s->map, nspp_vec_of(p)) >= s->clear_px - CLEAR_EPS_PX;
}

/* An edge between live vertices that the grid rejects: kept when exactly clear, and then
 * remembered so the later sight tests near it are exact too. */
static bool narrow_edge(nspp_gvd_space *s, nspp_point a, nspp_point b)
{
    if (!s->narrow_gaps)
        return false;
    /* The segment's own test (disks first) with the exact static test over its box. */
    float *w = s->narrow_box;
    const float old[4] = {w[0], w[1], w[2], w[3]};
    const bool any = s->narrow_any;
    const float x0 = (float)(a.x < b.x ? a.x : b.x), x1 = (float)(a.x > b.x ? a.x : b.x);
    const float y0 = (float)(a.y < b.y ? a.y : b.y), y1 = (float)(a.y > b.y ? a.y : b.y);
    w[0] = x0;
    w[1] = x1;
    w[2] = y0;
    w[3] = y1;
    s->narrow_any = true;
    const bool ok = nspp_gvd_segment_free(s, a, b);
    s->narrow_any = any || ok;
    if (any) { /* grow the old box by the kept piece, or restore it */
        w[0] = ok ? nspp_minf(old[0], x0) : old[0];
        w[1] = ok ? nspp_maxf(old[1], x1) : old[1];
        w[2] = ok ? nspp_minf(old[2], y0) : old[2];
        w[3] = ok ? nspp_maxf(old[3], y1) : old[3];
    }
    return ok;
}
#else
static bool narrow_vertex(const nspp_gvd_space *s, nspp_point p)
{
    (void)s;
    (void)p;
    return false;
}

static bool narrow_edge(nspp_gvd_space *s, nspp_point a, nspp_point b)
{
    (void)s;
    (void)a;
    (void)b;
    return false;
}
#endif

/* A vertex no edge through it can be free at: blocked cell (outside the endpoint
 * slack rules) or inside a dilated disk. */
static bool vertex_dead(const nspp_gvd_space *s, nspp_point p)
{
    if (!nspp_grid_point_free(s->grid, p) && !(NSPP_GVD_NARROW_GAPS && s->narrow_gaps && narrow_vertex(s, p)))
        return true;
    const nspp_vec v = nspp_vec_of(p);
    const int n_disks = s->n_disks;
    const nspp_disk *disks = s->disks;
    for (int k = 0; k < n_disks; k++) {
        const float R = s->disk_r[k];
        const float dx = v.x - disks[k].c.x;
        if (!(fabsf(dx) < R)) /* then dx^2 >= R^2 in float too: the same answer, sooner */
            continue;
        const float dy = v.y - disks[k].c.y;
        if (dx * dx + dy * dy < R * R)
            return true;
    }
    return false;
}

nspp_status nspp_gvd_build(nspp_graph *g, nspp_gvd_space *s, const nspp_diagram *d, uint32_t *nav, uint32_t *scratch,
                           int *n_kept)
{
    NSPP_ASSERT(g != NULL && s != NULL && d != NULL && nav != NULL && scratch != NULL && n_kept != NULL);
    *n_kept = 0;
    nspp_graph_reset(g);
    if (d->n_vertices > NSPP_GRAPH_MAX_NODES - 2)
        return NSPP_ERR_CAPACITY;
    bits_clear(nav, d->n_vertices);
    bits_clear(scratch, d->n_vertices);
    for (int i = 0; i < d->n_vertices; i++) {
        const nspp_point p = nspp_gvd_round(d->vertices[i]);
        (void)nspp_graph_add_node(g, p); /* fits: checked above */
        if (vertex_dead(s, p))
            bit_set(scratch, i);
    }
    for (int e = 0; e < d->n_edges; e++) {
        const int v[2] = {d->edges[e].vertex[0], d->edges[e].vertex[1]};
        if (v[0] < 0 || v[1] < 0 || v[0] >= d->n_vertices || v[1] >= d->n_vertices)
            continue; /* unbounded or malformed: not a link */
        if (bit_get(scratch, v[0]) || bit_get(scratch, v[1]))
            continue;
        if (!nspp_gvd_segment_free(s, g->pt[v[0]], g->pt[v[1]]) &&
            !(NSPP_GVD_NARROW_GAPS && s->narrow_gaps && narrow_edge(s, g->pt[v[0]], g->pt[v[1]])))
            continue;
        const nspp_status rc = nspp_graph_add_link(g, v[0], v[1]);
        if (rc != NSPP_OK)
            return rc;
        bit_set(nav, v[0]);
        bit_set(nav, v[1]);
        (*n_kept)++;
    }
    return NSPP_OK;
}

nspp_status nspp_gvd_attach(nspp_graph *g, nspp_gvd_space *s, const nspp_diagram *d, const uint32_t *nav,
                            uint32_t *scratch, int node, int site, bool to_node, float radius_px, int max_links,
                            int *n_links)
{
    NSPP_ASSERT(g != NULL && s != NULL && d != NULL && nav != NULL && scratch != NULL && n_links != NULL);
    NSPP_ASSERT(node >= 0 && node < g->n_nodes);
    *n_links = 0;
    const int nv = d->n_vertices;
    /* Mark the vertices of the cell of `site`. */
    bits_clear(scratch, nv);
    if (site >= 0) {
        /* Its cell's edges, or every edge (those with `site` are its cell's). */
        const bool cells = d->cell_start != NULL;
        const int k0 = cells ? d->cell_start[site] : 0, k1 = cells ? d->cell_start[site + 1] : d->n_edges;
        for (int k = k0; k < k1; k++) {
            const nspp_voronoi_edge *E = &d->edges[cells ? d->cell_edges[k] : k];
            if (E->site[0] != site && E->site[1] != site)
                continue;
            for (int j = 0; j < 2; j++)
                if (E->vertex[j] >= 0 && E->vertex[j] < nv)
                    bit_set(scratch, E->vertex[j]);
        }
    }
    const nspp_point p = g->pt[node];
    const float r2 = radius_px * radius_px;
    for (int pass = 0; pass < 2 && *n_links == 0; pass++) {
        for (int i = 0; i < nv; i++) {
            if (!bit_get(nav, i))
                continue;
            const nspp_point q = g->pt[i];
            const float dx = (float)(q.x - p.x), dy = (float)(q.y - p.y);
            /* Pass 0: own cell and neighbourhood; pass 1 (nothing visible): all. */
            if (pass == 0 && !bit_get(scratch, i) && dx * dx + dy * dy > r2)
                continue;
            const bool ok = to_node ? nspp_gvd_segment_free(s, q, p) : nspp_gvd_segment_free(s, p, q);
            if (!ok)
                continue;
            if (*n_links >= max_links)
                return NSPP_ERR_CAPACITY;
            const nspp_status rc = nspp_graph_add_link(g, node, i);
            if (rc != NSPP_OK)
                return rc;
            (*n_links)++;
        }
    }
    return *n_links > 0 ? NSPP_OK : NSPP_ERR_NO_PATH;
}
