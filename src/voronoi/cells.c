/* Cells (NSPP_VORONOI_CELLS; see internal.h and docs/voronoi-internals.md): the
 * border points in their exact counter-clockwise order, the border edges and corners
 * that close the cells along the bounds, and each site's cell as an ordered edge list. */
#include "internal.h"

#if NSPP_VORONOI_CELLS

/* Write one cell's k >= 2 entries into o[] in walk order from its first: entry j is
 * edge ce[j], entered at vertex from[j] and left at to[j]. at[v] is the entry entered at
 * vertex v (each vertex of a closed cell starts exactly one of its edges, so in a valid
 * diagram every vertex the walk reaches was set by this cell), so each step is O(1).
 * Returns 0 when the walk leaves the cell's entries, or comes back to the first before
 * or not after exactly k steps (never for a valid diagram; the unit tests assert it, and
 * their oracle checks every cell's order). */
static int chain_cell(vidx *o, const vidx *ce, const vidx *from, const vidx *to, int k, vidx *at)
{
    for (int j = 0; j < k; j++)
        at[from[j]] = (vidx)j;
    o[0] = ce[0];
    int cur = at[to[0]];
    for (int j = 1; j < k; j++) {
        if ((unsigned)(cur - 1) >= (unsigned)(k - 1)) /* outside 1 ... k - 1 */
            return 0;
        o[j] = ce[cur];
        cur = at[to[cur]];
    }
    return cur == 0;
}

/* Cell lists: entries gathered per rank (edges come in sweep order, so the fill writes
 * near each other), then each rank's
 * cell walked straight into its place in cell_edges, listed by input index (a
 * duplicate's cell is empty). site[0] is left of its edge's direction vertex[0] ->
 * vertex[1] (Voronoi edges by construction, border edges run counter-clockwise), so a
 * counter-clockwise walk of site[k]'s cell enters the edge at vertex[k] and leaves it at
 * vertex[1 - k]. Edge sites come in as ranks and leave as input indices. */
static void build_cells(nspp_voronoi *vd, int n, int m)
{
    vidx *rs = VOR_SCRATCH(vd)->u.c.rstart, *cs = vd->cell_start;
    vidx *ce = VOR_SCRATCH(vd)->u.c.ce, *from = VOR_SCRATCH(vd)->u.c.from, *to = VOR_SCRATCH(vd)->u.c.to;
    nspp_voronoi_edge *E = vd->edges;
    const int nv = vd->n_edges, ne = nv + vd->n_border_edges;
    for (int r = 0; r <= m; r++)
        rs[r] = 0;
    for (int e = 0; e < nv; e++) { /* Voronoi edges: two cells each */
        rs[E[e].site[0] + 1]++;
        rs[E[e].site[1] + 1]++;
    }
    for (int e = nv; e < ne; e++) /* border edges: one */
        rs[E[e].site[0] + 1]++;
    /* Output starts by input index (in cs), rank starts as fill cursors (in rs[1 ..]). */
    for (int i = 0; i <= n; i++)
        cs[i] = 0;
    for (int r = 0; r < m; r++) {
        cs[VOR_SCRATCH(vd)->sweep_site[r]] = rs[r + 1];
        rs[r + 1] = (vidx)(rs[r + 1] + rs[r]);
    }
    int k = 0;
    for (int i = 0; i <= n; i++) {
        const int c = cs[i];
        cs[i] = (vidx)k;
        k += c;
    }
    /* Fill, with rs[s] as the cursor of rank s: afterwards rs[s] is rank s + 1's start;
     * each edge's sites become input indices on the way. */
    const vidx *input = VOR_SCRATCH(vd)->sweep_site;
    for (int e = 0; e < nv; e++) {
        const nspp_voronoi_edge D = E[e];
        E[e].site[0] = input[D.site[0]];
        E[e].site[1] = input[D.site[1]];
        int at = rs[D.site[0]]++;
        ce[at] = (vidx)e;
        from[at] = D.vertex[0];
        to[at] = D.vertex[1];
        at = rs[D.site[1]]++;
        ce[at] = (vidx)e;
        from[at] = D.vertex[1];
        to[at] = D.vertex[0];
    }
    for (int e = nv; e < ne; e++) {
        const int at = rs[E[e].site[0]]++;
        E[e].site[0] = input[E[e].site[0]];
        ce[at] = (vidx)e;
        from[at] = E[e].vertex[0];
        to[at] = E[e].vertex[1];
    }
    for (int r = 0, b = 0; r < m; r++) {
        const int end = rs[r], c = end - b;
        vidx *o = VOR_SCRATCH(vd)->u.c.cell_edges + cs[VOR_SCRATCH(vd)->sweep_site[r]];
        if (c >= 2) {
            const int closed = chain_cell(o, ce + b, from + b, to + b, c, VOR_SCRATCH(vd)->u.c.at);
            NSPP_ASSERT(closed);
            (void)closed;
        } else if (c == 1) {
            o[0] = ce[b];
        }
        b = end;
    }
}

/* ------------------------------------------------------------------ border walk */

/* Sign of u - v: (bu - bv) du dv + nu dv - nv du, |bu - bv| <= 2^20 (two sites) so the
 * first term is < 2^62, the others < 2^75 (128-bit). Spans <= 1023 (no
 * NSPP_VORONOI_INT128): |bu - bv| < 2^10, den <= 2^11, |num| < 2^37 (a bounds coordinate
 * minus a site coordinate < 2^25): every term below 2^48. */
#if NSPP_VORONOI_INT128
static int bpos_cmp(bpos u, bpos v)
{
    const vw_i128 t = vw_add(vw_mul((u.base - v.base) * u.den, v.den), vw_sub(vw_mul(u.num, v.den), vw_mul(v.num, u.den)));
    return vw_sign(t);
}
#else
static int bpos_cmp(bpos u, bpos v)
{
    const int64_t s = (u.base - v.base) * u.den * v.den + u.num * v.den - v.num * u.den;
    return (s > 0) - (s < 0);
}
#endif

/* Perimeter order key along a side (increasing counter-clockwise in a y-up frame);
 * only a fallback for a bisector parallel to its side (never after border_locate). */
static inline float side_pos(int side, float x, float y)
{
    switch (side) {
    case 0: return x;
    case 1: return y;
    case 2: return -x;
    default: return -y;
    }
}

/* Counter-clockwise order of border points, exact (then by vertex index). Positions
 * along a side farther apart than tol decide in float: every border position is within
 * 10 2^-24 (w + h) of its true value (a vertex: site offset plus centre offset, each
 * below w + h, three roundings; a crossing: base plus num / den, two), so tol =
 * 2^-16 (w + h) leaves a margin of 6; closer ones use the exact crossings. */
static OUT_OF_LINE int border_tie(const nspp_point *p, nspp_rect r, const vor_border *a,
                                   const vor_border *b, float pa, float pb)
{
    const bpos u = side_cross(p, r, a->side, a->after, a->before);
    const bpos v = side_cross(p, r, b->side, b->after, b->before);
    int c;
    if (u.den == 0 || v.den == 0) {
        c = (pa > pb) - (pa < pb);
    } else {
        c = bpos_cmp(u, v);
        if (a->side >= 2)
            c = -c;
    }
    if (c != 0)
        return c < 0;
    return a->vertex < b->vertex;
}

/* Inline: the sides and the float positions decide almost every comparison of the sort. */
static ALWAYS_INLINE int border_less(const nspp_point *p, nspp_rect r, float tol, const vor_border *a,
                                     const vor_border *b)
{
    if (a->side != b->side)
        return a->side < b->side;
    const float pa = side_pos(a->side, a->x, a->y), pb = side_pos(b->side, b->x, b->y);
    if (pa + tol < pb)
        return 1;
    if (pb + tol < pa)
        return 0;
    return border_tie(p, r, a, b, pa, pb);
}


static int border_edge_add(nspp_voronoi *vd, int site, int a, int b)
{
    const int e = vd->n_edges + vd->n_border_edges;
    if (e >= MAXE)
        return -1;
    vd->n_border_edges++;
    vd->edges[e].site[0] = (vidx)site;
    vd->edges[e].site[1] = NONE;
    vd->edges[e].vertex[0] = (vidx)a;
    vd->edges[e].vertex[1] = (vidx)b;
    return e;
}

static nspp_status border_walk(nspp_voronoi *vd, const nspp_point *p, nspp_rect bounds, int nb, int only_site)
{
    const nspp_vec org = {(float)bounds.x0, (float)bounds.y0};
    vor_border *B = VOR_SCRATCH(vd)->u.x.border;
    /* Corners relative to the bounds origin (as every position until finish ends). */
    const float w = fl32((int64_t)bounds.x1 - bounds.x0), h = fl32((int64_t)bounds.y1 - bounds.y0);
    const float cxs[4] = {0.0f, w, w, 0.0f};
    const float cys[4] = {0.0f, 0.0f, h, h};
    const float tol = (w + h) * (1.0f / 65536.0f);
    /* Sort the border points counter-clockwise (insertion into a heap order). */
    for (int start = nb / 2 - 1, end = nb;; ) {
        int root;
        if (start >= 0) {
            root = start--;
        } else {
            if (--end <= 0)
                break;
            const vor_border t = B[0];
            B[0] = B[end];
            B[end] = t;
            root = 0;
        }
        for (;;) {
            int c = 2 * root + 1;
            if (c >= end)
                break;
            if (c + 1 < end && border_less(p, bounds, tol, &B[c], &B[c + 1]))
                c++;
            if (!border_less(p, bounds, tol, &B[root], &B[c]))
                break;
            const vor_border t = B[root];
            B[root] = B[c];
            B[c] = t;
            root = c;
        }
    }
    /* Several edges leaving one vertex on the bounds: one entry whose `after` is the
     * end of their chain. */
    int m = 0;
    for (int i = 0; i < nb;) {
        int j = i + 1;
        while (j < nb && B[j].vertex == B[i].vertex)
            j++;
        int last = j - 1;
        for (int k = i; k < j; k++) {
            int is_before = 0;
            for (int q = i; q < j; q++)
                if (q != k && B[q].before == B[k].after)
                    is_before = 1;
            if (!is_before) {
                last = k;
                break;
            }
        }
        vor_border t = B[i];
        t.after = B[last].after;
        B[m++] = t;
        i = j;
    }
    nb = m;
    int corner_v[4] = {NONE, NONE, NONE, NONE};
    for (int i = 0; i < nb; i++) {
        const int side = B[i].side;
        if (B[i].corner) {
            corner_v[side] = B[i].vertex;
            vd->vertex_flags[B[i].vertex] |= NSPP_VORONOI_VERTEX_CORNER;
        }
    }
    for (int k = 0; k < 4; k++) {
        if (corner_v[k] < 0) {
            corner_v[k] = vertex_add(vd, org, cxs[k], cys[k], NSPP_VORONOI_VERTEX_BORDER | NSPP_VORONOI_VERTEX_CORNER);
            if (corner_v[k] < 0)
                return NSPP_ERR_CAPACITY;
        }
    }
    if (nb == 0) {
        /* One cell is the whole box. */
        for (int k = 0; k < 4; k++)
            if (border_edge_add(vd, only_site, corner_v[k], corner_v[(k + 1) & 3]) < 0)
                return NSPP_ERR_CAPACITY;
        return NSPP_OK;
    }
    for (int i = 0; i < nb; i++) {
        const vor_border *a = &B[i], *b = &B[(i + 1) % nb];
        int from = a->vertex;
        /* Corners strictly after a and strictly before b, cyclically. */
        const int stop = b->side + (i + 1 == nb ? 4 : 0);
        for (int k = a->side + 1; k <= stop; k++) {
            const int cv = corner_v[k & 3];
            if (k == stop && cv == b->vertex)
                break;
            if (border_edge_add(vd, a->after, from, cv) < 0)
                return NSPP_ERR_CAPACITY;
            from = cv;
        }
        if (from != b->vertex)
            if (border_edge_add(vd, a->after, from, b->vertex) < 0)
                return NSPP_ERR_CAPACITY;
    }
    return NSPP_OK;
}

static nspp_status nspp_vor_cells(nspp_voronoi *vd, const nspp_point *p, nspp_rect bounds, int nb, int n, int m)
{
    const nspp_status st = border_walk(vd, p, bounds, nb, 0); /* rank 0: the one cell when no edge meets the bounds */
    if (st != NSPP_OK)
        return st;
    build_cells(vd, n, m); /* and edge sites back to input indices */
    return NSPP_OK;
}

int nspp_voronoi_cell(const nspp_voronoi *vd, int i, const nspp_vor_index **edges)
{
    NSPP_ASSERT(vd != NULL && edges != NULL);
    NSPP_ASSERT(i >= 0 && i < vd->n_sites);
    *edges = VOR_CSCRATCH(vd)->u.c.cell_edges + vd->cell_start[i];
    return vd->cell_start[i + 1] - vd->cell_start[i];
}
#endif
