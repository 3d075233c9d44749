/* libFuzzer target: bytes -> up to 200 integer sites in a small box -> nspp_voronoi_build.
 * Input: byte 0 chooses the box side S (bits 0-1: 8, 64, 880, 2^20 - 1 px), its offset
 * (bits 2-3: 0, -S/2, +1 000 003, 2^22 where floats are 0.5 px apart; with the environment
 * variable FUZZ_VORONOI_TOP=1: the top of the coordinate range, 2^30 - 1 - S, see
 * tests/data/fuzz_voronoi_top_range_clip.bin) and the bounds (bit 4:
 * the box itself, or the box grown by S/4 + 1); then each coordinate is 1 (S <= 64),
 * 2 (880) or 3 bytes (2^20 - 1) reduced mod S + 1. Small boxes make duplicates,
 * collinear and co-circular sites frequent.
 * Oracle (abort() on violation): status NSPP_OK; site_rep / n_duplicates; every vertex
 * inside the bounds; every Voronoi edge separates two distinct representative sites, its
 * endpoints and midpoint are equidistant to both and no site is strictly closer
 * (tolerance relative to the box and the float resolution of the coordinates);
 * Euler: V - E + (m + 1) = 2, V <= 2m + 2, E <= 3m + 1 for m distinct sites; each cell
 * is a closed counter-clockwise chain of its own edges, each Voronoi edge in exactly two
 * cells and each border edge in one, and the cell areas add up to the bounds area. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <nspp/voronoi.h>

#define MAX_N 200

static nspp_voronoi vd;
static nspp_point sites[MAX_N];
static int uses[NSPP_VORONOI_MAX_EDGES];

static int n_in;
static nspp_rect box_in;

/* The input and the diagram, printed before abort() to make reports self-contained. */
static void dump(void)
{
    fprintf(stderr, "bounds %d %d %d %d, %d sites:", (int)box_in.x0, (int)box_in.y0, (int)box_in.x1,
            (int)box_in.y1, n_in);
    for (int i = 0; i < n_in && i < 40; i++)
        fprintf(stderr, " (%d,%d)", (int)sites[i].x, (int)sites[i].y);
    fprintf(stderr, "\nV %d E %d border %d\n", vd.n_vertices, vd.n_edges, vd.n_border_edges);
    for (int v = 0; v < vd.n_vertices && v < 60; v++)
        fprintf(stderr, "  v%d (%.3f, %.3f) flags %u\n", v, (double)vd.vertices[v].x, (double)vd.vertices[v].y,
                (unsigned)vd.vertex_flags[v]);
    for (int e = 0; e < vd.n_edges + vd.n_border_edges && e < 90; e++)
        fprintf(stderr, "  e%d sites %d %d vertices %d %d\n", e, vd.edges[e].site[0], vd.edges[e].site[1],
                vd.edges[e].vertex[0], vd.edges[e].vertex[1]);
}

static void fail(const char *what, long a, long b)
{
    fprintf(stderr, "fuzz oracle: %s (%ld, %ld)\n", what, a, b);
    dump();
    abort();
}

static double dist(nspp_vec p, nspp_point s)
{
    const double dx = (double)p.x - (double)s.x, dy = (double)p.y - (double)s.y;
    return sqrt(dx * dx + dy * dy);
}

/* Equidistance of p to the edge's sites and no closer site. */
static void check_point(nspp_vec p, int s0, int s1, int n, double tol, int e)
{
    const double d0 = dist(p, sites[s0]), d1 = dist(p, sites[s1]);
    if (fabs(d0 - d1) > 2.0 * tol)
        fail("edge point not equidistant to its two sites", e, (long)(fabs(d0 - d1) * 1000.0));
    const double dm = d0 < d1 ? d0 : d1;
    for (int k = 0; k < n; k++)
        if (dist(p, sites[k]) < dm - 2.0 * tol)
            fail("a site is strictly closer to an edge point than the edge's sites", e, k);
}

static int top_range(void)
{
    static int v = -1;
    if (v < 0) {
        const char *e = getenv("FUZZ_VORONOI_TOP");
        v = e && e[0] == '1';
    }
    return v;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 1)
        return 0;
    static const int32_t side[4] = {8, 64, 880, 1048575};
    const int32_t S = side[data[0] & 3];
    const int32_t grow = (data[0] & 16) ? S / 4 + 1 : 0;
    int32_t off = 0;
    switch ((data[0] >> 2) & 3) {
    case 1: off = -S / 2; break;
    case 2: off = 1000003; break;
    case 3: off = top_range() ? NSPP_VORONOI_COORD_LIMIT - S - grow : 4194304; break;
    default: break;
    }
    const size_t bpc = S <= 64 ? 1 : (S <= 880 ? 2 : 3);
    size_t n = (size - 1) / (2 * bpc);
    if (n > MAX_N)
        n = MAX_N;
    const uint8_t *q = data + 1;
    for (size_t i = 0; i < n; i++) {
        int32_t c[2];
        for (int k = 0; k < 2; k++) {
            uint32_t v = 0;
            for (size_t b = 0; b < bpc; b++)
                v = v << 8 | *q++;
            c[k] = (int32_t)(v % (uint32_t)(S + 1));
        }
        sites[i].x = off + c[0];
        sites[i].y = off + c[1];
    }
    const nspp_rect bounds = {off - grow, off - grow, off + S + grow, off + S + grow};
    const int nn = (int)n;
    n_in = nn;
    box_in = bounds;
    const nspp_status st = nspp_voronoi_build(&vd, sites, nn, bounds);
    if (st != NSPP_OK)
        fail("nspp_voronoi_build rejected valid input", st, nn);
    if (vd.n_sites != nn)
        fail("n_sites", vd.n_sites, nn);
    if (nn == 0)
        return 0;

    /* Duplicates: the first occurrence represents. */
    int m = 0;
    for (int i = 0; i < nn; i++) {
        int first = i;
        for (int j = 0; j < i; j++)
            if (sites[j].x == sites[i].x && sites[j].y == sites[i].y) {
                first = j;
                break;
            }
        if (vd.site_rep[i] != first)
            fail("site_rep is not the first occurrence", i, vd.site_rep[i]);
        m += first == i;
    }
    if (vd.n_duplicates != nn - m)
        fail("n_duplicates", vd.n_duplicates, nn - m);

    const double M = fabs((double)off) + (double)S + (double)grow;
    const double tol = 1e-4 * (double)S + 4.0 * M / 8388608.0 + 1e-3;
    const int V = vd.n_vertices, E = vd.n_edges, EB = vd.n_border_edges;
    if (V < 0 || E < 0 || EB < 0 || V > NSPP_VORONOI_MAX_VERTICES || E + EB > NSPP_VORONOI_MAX_EDGES)
        fail("counts out of capacity", V, E + EB);
    for (int v = 0; v < V; v++) {
        const nspp_vec p = vd.vertices[v];
        if (!(p.x >= (float)bounds.x0 - tol && p.x <= (float)bounds.x1 + tol && p.y >= (float)bounds.y0 - tol &&
              p.y <= (float)bounds.y1 + tol))
            fail("vertex outside the bounds", v, V);
    }
    /* Euler on the clipped planar graph (faces: m cells + the outside). */
    if (V - (E + EB) + m + 1 != 2)
        fail("Euler: V - E + F != 2", V, E + EB);
    if (V > 2 * m + 2 || E + EB > 3 * m + 1)
        fail("Euler bounds", V, E + EB);

    for (int e = 0; e < E + EB; e++) {
        const nspp_voronoi_edge *ed = &vd.edges[e];
        const int s0 = ed->site[0], s1 = ed->site[1], v0 = ed->vertex[0], v1 = ed->vertex[1];
        if (v0 < 0 || v0 >= V || v1 < 0 || v1 >= V)
            fail("edge vertex index", e, v0 < 0 || v0 >= V ? v0 : v1);
        if (v0 == v1)
            fail("zero-length edge (one vertex at both ends)", e, v0);
        if (s0 < 0 || s0 >= nn || vd.site_rep[s0] != s0)
            fail("edge site[0] is not a representative site", e, s0);
        if (e >= E) {
            if (s1 != NSPP_VORONOI_NONE)
                fail("border edge with a second site", e, s1);
            continue;
        }
        if (s1 < 0 || s1 >= nn || vd.site_rep[s1] != s1 || s1 == s0)
            fail("edge site[1] is not a second representative site", e, s1);
        const nspp_vec a = vd.vertices[v0], b = vd.vertices[v1];
        const nspp_vec mid = {0.5f * (a.x + b.x), 0.5f * (a.y + b.y)};
        check_point(a, s0, s1, nn, tol, e);
        check_point(b, s0, s1, nn, tol, e);
        check_point(mid, s0, s1, nn, tol, e);
    }

    /* Cells: closed CCW chains of own edges; areas add up to the bounds. */
    memset(uses, 0, sizeof uses);
    double total = 0.0, perim = 0.0;
    for (int i = 0; i < nn; i++) {
        const nspp_vor_index *ce;
        const int k = nspp_voronoi_cell(&vd, i, &ce);
        if (vd.site_rep[i] != i) {
            if (k != 0)
                fail("duplicate site with a non-empty cell", i, k);
            continue;
        }
        if (k < 3)
            fail("cell with fewer than 3 edges", i, k);
        double area = 0.0;
        for (int j = 0; j < k; j++) {
            const int e = ce[j], f = ce[(j + 1) % k];
            if (e < 0 || e >= E + EB)
                fail("cell edge index", i, e);
            uses[e]++;
            const nspp_voronoi_edge *a = &vd.edges[e], *b = &vd.edges[f < 0 || f >= E + EB ? e : f];
            if (a->site[0] != i && a->site[1] != i)
                fail("cell edge does not belong to the site", i, e);
            int shared = -1;
            for (int x = 0; x < 2; x++)
                for (int y = 0; y < 2; y++)
                    if (a->vertex[x] == b->vertex[y])
                        shared = a->vertex[x];
            if (shared < 0)
                fail("consecutive cell edges share no vertex", i, e);
            const int other = a->vertex[0] == shared ? a->vertex[1] : a->vertex[0];
            /* edge e runs other -> shared in the walk */
            const double ax = (double)vd.vertices[other].x - sites[i].x, ay = (double)vd.vertices[other].y - sites[i].y;
            const double bx = (double)vd.vertices[shared].x - sites[i].x, by = (double)vd.vertices[shared].y - sites[i].y;
            area += 0.5 * (ax * by - bx * ay);
            perim += sqrt((ax - bx) * (ax - bx) + (ay - by) * (ay - by));
        }
        if (area < -(1e-9 * (double)S * (double)S + 4.0 * tol * (double)S))
            fail("cell not counter-clockwise (y-up)", i, (long)area);
        total += area;
    }
    for (int e = 0; e < E + EB; e++)
        if (uses[e] != (e < E ? 2 : 1))
            fail("edge not in exactly its cells", e, uses[e]);
    const double W = (double)(bounds.x1 - bounds.x0), A = W * W;
    if (fabs(total - A) > 1e-6 * A + 4.0 * tol * perim)
        fail("cell areas do not add up to the bounds area", (long)total, (long)A);
    return 0;
}
