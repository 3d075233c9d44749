/* Clipping (see internal.h and docs/voronoi-internals.md): which vertices lie
 * inside the bounds, the edges cut at the bounds and compacted, and the points where
 * they meet the bounds. Positions are float and never decide the diagram's topology;
 * whether a vertex near a side lies inside is decided exactly (vertex_place), and with
 * cells so is the side a crossing lies on and its order along the perimeter
 * (border_locate here, the order in cells.c). Without cells nothing is ordered
 * there and a clipped end takes the float clip's side. */
#include <math.h>

#include "internal.h"

typedef struct clipctx {
    float x0, y0, x1, y1;
} clipctx;

static int border_side(const clipctx *b, float x, float y)
{
    if (y == b->y0 && x < b->x1)
        return 0;
    if (x == b->x1 && y < b->y1)
        return 1;
    if (y == b->y1 && x > b->x0)
        return 2;
    return 3;
}

/* Coordinate where side k starts along it (its start corner belongs to it); side k
 * ends where side k + 2 starts. Sides 0, 1 run towards +x, +y; sides 2, 3 back. */
static inline int64_t side_start(nspp_rect r, int k)
{
    return k == 0 ? r.x0 : (k == 1 ? r.y0 : (k == 2 ? r.x1 : r.y1));
}

/* With cells, a border point's exact side (border_locate), and which cell follows it
 * along the perimeter (border_cells), for the border walk; edges keep rank sites until
 * the cells are built (edge_site_out). Without cells nothing is ordered along the
 * perimeter: a point keeps the side the float clip found (next to a corner it may be
 * the neighbouring one, and the exact crossing is then clamped to that corner, within
 * round-off of the true point), and edges get input indices here. */
#if NSPP_VORONOI_CELLS
/* Sign of (base + num / den) - c, c an integer bounds coordinate: |c - base| den < 2^53. */
static int bpos_cmp_int(bpos o, int64_t c)
{
    const int64_t t = o.num - (c - o.base) * o.den;
    return (t > 0) - (t < 0);
}

/* The side the crossing of bisector (a, b) near side k (float clipping) really lies on,
 * exactly; *corner when it is that side's start corner. */
static int border_locate(const nspp_point *p, nspp_rect r, int side, int a, int b, int *corner)
{
    *corner = 0;
    for (int it = 0; it < 4; it++) {
        const bpos o = side_cross(p, r, side, a, b);
        if (o.den == 0)
            break;
        const int g = side < 2 ? 1 : -1;
        const int cs = g * bpos_cmp_int(o, side_start(r, side));
        if (cs < 0) {
            side = (side + 3) & 3;
            continue;
        }
        if (g * bpos_cmp_int(o, side_start(r, (side + 2) & 3)) >= 0) {
            side = (side + 1) & 3;
            continue;
        }
        *corner = cs == 0;
        break;
    }
    return side;
}

static inline void border_cells(vor_border *c, int side, int corner, int sl, int sr, int64_t dx, int64_t dy)
{
    c->side = (uint8_t)side;
    c->corner = (uint8_t)corner;
    static const int tx[4] = {1, 0, -1, 0}, ty[4] = {0, 1, 0, -1};
    /* sl is left of d: the perimeter just after this point is in sl's cell when the
     * perimeter tangent points to the left of d. */
    int64_t cr = dx * ty[side] - dy * tx[side];
    if (cr == 0) {
        const int ps = (side + 3) & 3;
        cr = dx * ty[ps] - dy * tx[ps];
    }
    c->after = (vidx)(cr > 0 ? sl : sr);
    c->before = (vidx)(cr > 0 ? sr : sl);
}

static inline vidx edge_site_out(const nspp_voronoi *vd, vidx s)
{
    (void)vd;
    return s;
}
#else
static inline int border_locate(const nspp_point *p, nspp_rect r, int side, int a, int b, int *corner)
{
    (void)p, (void)r, (void)a, (void)b;
    *corner = 0;
    return side;
}

static inline void border_cells(vor_border *c, int side, int corner, int sl, int sr, int64_t dx, int64_t dy)
{
    (void)c, (void)side, (void)corner, (void)sl, (void)sr, (void)dx, (void)dy;
}

static inline vidx edge_site_out(const nspp_voronoi *vd, vidx s)
{
    return VOR_CSCRATCH(vd)->sweep_site[s];
}
#endif

/* Position of the point where bisector (sl, sr) meets side `side`, from the exact crossing
 * (base + num / den, two roundings), clamped to the side (its start corner when
 * `corner`; a bisector parallel to the side keeps (x, y)). */
static void border_pos(const clipctx *bc, const nspp_point *p, nspp_rect r, int side, int sl, int sr, int corner,
                       float *x, float *y)
{
    const bpos o = side_cross(p, r, side, sl, sr);
    const int64_t org = side & 1 ? r.y0 : r.x0;
    float t = o.den != 0 ? fl32(o.base - org) + fl64(o.num) / fl32(o.den) : ((side & 1) ? *y : *x);
    if (NSPP_VORONOI_CELLS && corner)
        t = fl32(side_start(r, side) - org);
    const float hi = side & 1 ? bc->y1 : bc->x1;
    t = t < 0.0f ? 0.0f : (t > hi ? hi : t);
    const float f = side == 0 ? bc->y0 : (side == 1 ? bc->x1 : (side == 2 ? bc->y1 : bc->x0));
    *x = side & 1 ? f : t;
    *y = side & 1 ? t : f;
}

/* Record that edge (sl, sr) with direction d (integer) meets the bounds at (x, y)
 * (float, relative to the bounds origin; a clipped point's position is recomputed
 * from the exact crossing). */
static int border_add(nspp_voronoi *vd, int *nb, const clipctx *bc, const nspp_point *p, nspp_rect r, float x,
                      float y, int vertex, int sl, int sr, int64_t dx, int64_t dy)
{
    if (*nb >= MAXV)
        return -1;
    vor_border *c = &VOR_SCRATCH(vd)->u.x.border[(*nb)++];
    int corner;
    const int side = border_locate(p, r, border_side(bc, x, y), sl, sr, &corner);
    if (vertex < 0)
        border_pos(bc, p, r, side, sl, sr, corner, &x, &y);
    c->x = x;
    c->y = y;
    c->vertex = (vidx)vertex;
    border_cells(c, side, corner, sl, sr, dx, dy);
    return *nb - 1;
}

/* An edge of the compacted list: its vertices, and its sites (ranks with cells, which
 * are built by rank; input indices without). */
static ALWAYS_INLINE void edge_keep(nspp_voronoi *vd, int ne, int v0, int v1, const nspp_voronoi_edge *E)
{
    nspp_voronoi_edge *K = &vd->edges[ne];
    const vidx s0 = edge_site_out(vd, E->site[0]), s1 = edge_site_out(vd, E->site[1]);
    K->vertex[0] = (vidx)v0;
    K->vertex[1] = (vidx)v1;
    K->site[0] = s0;
    K->site[1] = s1;
}

/* Clip the edges to the bounds and compact them in the same pass: an edge with both
 * ends inside is kept as it is, one with an end outside is cut at the bounds (a border
 * point, whose vertex will be nv + its number among the new ones), one that misses the
 * bounds or only touches them is dropped. remap: the kept vertices' new indices, NONE for
 * the others and at index NONE. */
static nspp_status clip_edges(nspp_voronoi *vd, const nspp_point *p, nspp_rect bounds, const vidx *remap, int nv,
                              int *n_border)
{
    /* Relative to the bounds origin (exact for the box's own corners up to 2^24 px). */
    const clipctx bc = {0.0f, 0.0f, fl32((int64_t)bounds.x1 - bounds.x0), fl32((int64_t)bounds.y1 - bounds.y0)};
    int nb = 0, ne = 0, nnew = 0;
    const int n_swept = vd->n_edges; /* a local: the stores below may alias it */
    for (int e = 0; e < n_swept; e++) {
        const nspp_voronoi_edge *E = &vd->edges[e];
        if (E->site[0] < 0)
            continue;
        const int v0 = E->vertex[0], v1 = E->vertex[1];
        const int r0 = remap[v0], r1 = remap[v1]; /* remap[NONE] is NONE */
        if ((r0 | r1) >= 0) {
            edge_keep(vd, ne++, r0, r1, E);
            continue;
        }
        const int in0 = r0 >= 0, in1 = r1 >= 0;
        const nspp_point sl = p[E->site[0]], sr = p[E->site[1]];
        const int64_t dx = (int64_t)sl.y - sr.y, dy = (int64_t)sr.x - sl.x;
        /* Parametrise along the exact direction d from an accurate finite base point
         * (a far-away vertex has a large float error, never use it as the base). */
        const float ux = fl32(dx), uy = fl32(dy);
        float px, py, ta = -INFINITY, tb = INFINITY;
        if (v0 >= 0 && v1 >= 0) {
            const nspp_vec a = vd->vertices[v0], c = vd->vertices[v1];
            const int base0 = in0 || (!in1 && fabsf(a.x) + fabsf(a.y) <= fabsf(c.x) + fabsf(c.y));
            const nspp_vec bp = base0 ? a : c, op = base0 ? c : a;
            px = bp.x;
            py = bp.y;
            const float t_other = ((op.x - px) * ux + (op.y - py) * uy) / (ux * ux + uy * uy);
            if (base0) {
                ta = 0.0f;
                tb = t_other > 0.0f ? t_other : 0.0f;
            } else {
                tb = 0.0f;
                ta = t_other < 0.0f ? t_other : 0.0f;
            }
        } else if (v0 >= 0) {
            px = vd->vertices[v0].x;
            py = vd->vertices[v0].y;
            ta = 0.0f;
        } else if (v1 >= 0) {
            px = vd->vertices[v1].x;
            py = vd->vertices[v1].y;
            tb = 0.0f;
        } else {
            px = 0.5f * (fl32((int64_t)sl.x - bounds.x0) + fl32((int64_t)sr.x - bounds.x0));
            py = 0.5f * (fl32((int64_t)sl.y - bounds.y0) + fl32((int64_t)sr.y - bounds.y0));
        }
        /* Liang-Barsky against the closed bounds. */
        const float pp[4] = {-ux, ux, -uy, uy};
        const float qq[4] = {px - bc.x0, bc.x1 - px, py - bc.y0, bc.y1 - py};
        int sa = -1, sb = -1, reject = 0;
        for (int k = 0; k < 4; k++) {
            if (pp[k] == 0.0f) {
                if (qq[k] < 0.0f)
                    reject = 1;
                continue;
            }
            const float r = qq[k] / pp[k];
            if (pp[k] < 0.0f) {
                if (r > ta) {
                    ta = r;
                    sa = k;
                }
            } else if (r < tb) {
                tb = r;
                sb = k;
            }
        }
        if (in0) {
            ta = 0.0f, sa = -1;
            if (tb < 0.0f)
                tb = 0.0f;
        }
        if (in1) {
            tb = 0.0f, sb = -1;
            if (ta > tb)
                ta = tb;
        }
        if (reject || ta > tb || (!(ta > -INFINITY) || !(tb < INFINITY)))
            continue;
        if (ta == tb) {
            /* Touches the bounds in one point: an inside vertex on the border. */
            const int kv = in0 ? v0 : (in1 ? v1 : NONE);
            if (kv >= 0) {
                if (border_add(vd, &nb, &bc, p, bounds, vd->vertices[kv].x, vd->vertices[kv].y, kv, E->site[0],
                               E->site[1], dx, dy) < 0)
                    return NSPP_ERR_CAPACITY;
            }
            continue;
        }
        int ends[2];
        for (int end = 0; end < 2; end++) {
            const int inside = end ? in1 : in0;
            if (inside) {
                ends[end] = end ? r1 : r0;
                continue;
            }
            const float t = end ? tb : ta;
            const int side = end ? sb : sa;
            float x = px + t * ux, y = py + t * uy;
            /* Snap onto the side that clipped it, clamp the other coordinate. */
            if (side == 0)
                x = bc.x0;
            else if (side == 1)
                x = bc.x1;
            else if (side == 2)
                y = bc.y0;
            else if (side == 3)
                y = bc.y1;
            x = x < bc.x0 ? bc.x0 : (x > bc.x1 ? bc.x1 : x);
            y = y < bc.y0 ? bc.y0 : (y > bc.y1 ? bc.y1 : y);
            if (border_add(vd, &nb, &bc, p, bounds, x, y, NONE, E->site[0], E->site[1], dx, dy) < 0)
                return NSPP_ERR_CAPACITY;
            ends[end] = nv + nnew++;
        }
        edge_keep(vd, ne++, ends[0], ends[1], E);
    }
    vd->n_edges = ne;
    *n_border = nb;
    return NSPP_OK;
}

/* Whether the circle centre a + (nx, ny) / d (t = {nx, ny, d}, d > 0) lies in the closed
 * bounds (side = x0, x1, y0, y1), exactly: per side the sign of n - lo d (x0, y0) or
 * hi d - n (x1, y1), lo and hi the sides relative to a (below 2^25: coordinates within
 * NSPP_VORONOI_COORD_LIMIT). A centre exactly on a side gets that coordinate of its float
 * position (*pos, relative to the bounds origin; wh the box's width and height) set to
 * the side. Small spans (d < 2^22, |n| < 2^32) in int64, else 128-bit products. */
COLD_CALL static int vertex_place(int small, const int32_t a[2], const int64_t t[3], const int32_t side[4],
                                  const float wh[2], nspp_vec *pos)
{
    const int64_t d = t[2];
    int in = 1;
    for (int k = 0; k < 4; k++) {
        const int64_t n = t[k >> 1], lim = (int64_t)side[k] - a[k >> 1];
        int c; /* sign of n - lim d */
        if (small || !NSPP_VORONOI_INT128) {
            const int64_t ld = SMUL((int32_t)lim, (int32_t)d); /* |lim| < 2^26, d < 2^22 */
            c = (n > ld) - (n < ld);
        } else {
            c = vw_cmp(vw_mul(n, 1), vw_mul(lim, d));
        }
        if (k & 1)
            c = -c; /* >= 0: on the inner side of side k */
        if (c < 0)
            in = 0;
        else if (c == 0)
            *(k < 2 ? &pos->x : &pos->y) = (k & 1) ? wh[k >> 1] : 0.0f;
    }
    return in;
}

/* The exact decision for a vertex whose float position (x, y) is clearly inside (the
 * margin's proof, NSPP_VORONOI_CHECKS). */
static int vertex_place_probe(int small, const int32_t a[2], const int64_t t[3], const int32_t side[4],
                              const float wh[2], float x, float y)
{
    nspp_vec probe = {x, y};
    return vertex_place(small, a, t, side, wh, &probe);
}
static int vertex_inside_exact(const nspp_voronoi *vd, const nspp_point *p, int v, int small, const int32_t side[4],
                               const float wh[2])
{
    vidx t[4];
    vt_get(vd, v, t);
    const nspp_point a = p[t[0]];
    int64_t terms[3];
    circle_terms(a, p[t[1]], p[t[2]], terms);
    const int32_t at[2] = {a.x, a.y};
    return vertex_place_probe(small, at, terms, side, wh, vd->vertices[v].x, vd->vertices[v].y);
}

COLD_CALL static nspp_status nspp_vor_clip(nspp_voronoi *vd, const nspp_point *p, nspp_rect bounds, int merged,
                                           int small, int *n_border)
{
    const nspp_vec org = {(float)bounds.x0, (float)bounds.y0};
    /* Positions relative to the bounds origin until the end (clipping and border points
     * keep the box's resolution wherever it lies, tests/data/fuzz_voronoi_top_range_clip.bin). */
    const clipctx bc = {0.0f, 0.0f, fl32((int64_t)bounds.x1 - bounds.x0), fl32((int64_t)bounds.y1 - bounds.y0)};
    /* Resolve merged vertices, drop dead edges' references. */
    for (int e = 0; merged && e < vd->n_edges; e++) {
        nspp_voronoi_edge *E = &vd->edges[e];
        if (E->site[0] < 0)
            continue;
        for (int k = 0; k < 2; k++)
            if (E->vertex[k] >= 0)
                E->vertex[k] = (vidx)vfind(vd, E->vertex[k]);
    }
    /* Vertex positions from their sites, and which are kept: those inside the bounds
     * (each is an end of kept edges: its live edges start inside), numbered in order in
     * remap[] (NONE: dropped, or merged into another); clip_edges compacts the edges with
     * these indices. */
    const float margin = 4e-6f * (bc.x1 + bc.y1), wh[2] = {bc.x1, bc.y1};
    const int32_t side[4] = {bounds.x0, bounds.x1, bounds.y0, bounds.y1};
    const float hi_x = wh[0] - margin, hi_y = wh[1] - margin;
#define CLEARLY_INSIDE(x, y) ((x) > margin && (x) < hi_x && (y) > margin && (y) < hi_y)
    vidx *remap = VOR_SCRATCH(vd)->u.x.remap + 1; /* remap[NONE]: an edge's missing end */
    remap[NONE] = NONE;
    int nv = 0;
    const int n_vert = vd->n_vertices; /* a local: the stores below may alias it */
    for (int v = 0; v < n_vert; v++) {
        float x = 0.0f, y = 0.0f;
        if (NSPP_VORONOI_EVENT_VERTEX) {
            /* The position is in place (circle_event); the circle only near a side. A
             * vertex merged into another has a NaN x there, never clearly inside. */
            x = vd->vertices[v].x, y = vd->vertices[v].y;
            if (CLEARLY_INSIDE(x, y)) {
                VOR_CHECK(vertex_inside_exact(vd, p, v, small, side, wh));
                remap[v] = (vidx)nv++;
                continue;
            }
        }
        if (merged && VOR_SCRATCH(vd)->u.s.vparent[v] != v) {
            remap[v] = NONE;
            continue;
        }
        vidx t[4];
        vt_get(vd, v, t);
        const nspp_point a = p[t[0]];
        int64_t terms[3];
        circle_terms(a, p[t[1]], p[t[2]], terms);
        if (!NSPP_VORONOI_EVENT_VERTEX) {
            const float d = fl_cross(terms[2]);
            x = fl32((int64_t)a.x - bounds.x0) + fl64(terms[0]) / d;
            y = fl32((int64_t)a.y - bounds.y0) + fl64(terms[1]) / d;
        }
        /* Clearly inside (the usual case), or decided exactly: within float round-off of
         * a side (below 1e-6 (w + h) for a position near the box; the margin is 4 times
         * that) or outside; a vertex exactly on a side is snapped onto it (clip_edges then
         * sees an edge that leaves there touch the box). */
        nspp_vec *pos = &vd->vertices[v];
        pos->x = x;
        pos->y = y;
        const int32_t at[2] = {a.x, a.y};
        const int inside = CLEARLY_INSIDE(x, y) || vertex_place(small, at, terms, side, wh, pos);
        VOR_CHECK(inside == vertex_place_probe(small, at, terms, side, wh, x, y)); /* the margin */
        remap[v] = (vidx)(inside ? nv++ : NONE);
    }
#undef CLEARLY_INSIDE
    int nb = 0;
    const nspp_status st = clip_edges(vd, p, bounds, remap, nv, &nb);
    if (st != NSPP_OK)
        return st;
    /* Compact the vertices; from here on positions are absolute px. */
    for (int v = 0; v < n_vert; v++) {
        const int r = remap[v];
        if (r < 0)
            continue;
        vd->vertices[r].x = vd->vertices[v].x + org.x;
        vd->vertices[r].y = vd->vertices[v].y + org.y;
        vd->vertex_flags[r] = 0;
    }
    vd->n_vertices = nv;
    /* Border points: a vertex on the bounds is flagged, the others are new vertices in
     * their order (the indices clip_edges gave them). */
    for (int i = 0; i < nb; i++) {
        vor_border *c = &VOR_SCRATCH(vd)->u.x.border[i];
        if (c->vertex >= 0) {
            c->vertex = remap[c->vertex];
            vd->vertex_flags[c->vertex] = NSPP_VORONOI_VERTEX_BORDER;
        } else {
            const int v = vertex_add(vd, org, c->x, c->y, NSPP_VORONOI_VERTEX_BORDER);
            if (v < 0)
                return NSPP_ERR_CAPACITY;
            c->vertex = (vidx)v;
        }
    }
    vd->n_border_edges = 0;
    *n_border = nb;
    return NSPP_OK;
}
