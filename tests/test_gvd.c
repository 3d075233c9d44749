#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include <nspp/geom.h>
#include <nspp/grid.h>
#include <nspp/gvd.h>

static nspp_grid grid;
static nspp_graph graph;
static uint32_t nav[NSPP_GVD_BITSET_WORDS], scratch[NSPP_GVD_BITSET_WORDS];

static const nspp_point square[4] = {{400, 400}, {500, 400}, {500, 500}, {400, 500}};
/* An L (concave at (300, 200)), clockwise in y-up. */
static const nspp_point ell[6] = {{200, 100}, {200, 300}, {300, 300}, {300, 200}, {400, 200}, {400, 100}};

static const float R_ROBOT = 20.0f, MARGIN = 2.0f, CELL = 4.0f;

static nspp_map make_map(const nspp_polygon *polys, int n)
{
    nspp_map m = {{0, 0, 880, 880}, NSPP_WORLD_RECT, polys, n};
    return m;
}

static float grid_clear(void)
{
    return R_ROBOT + MARGIN + 0.70710678f * CELL;
}

static void build_grid(const nspp_map *m)
{
    assert_int_equal(nspp_grid_init(&grid, m->bounds, (int32_t)CELL), NSPP_OK);
    assert_int_equal(nspp_grid_add_boundary_rect(&grid, NSPP_LAYER_STATIC, m->bounds, grid_clear()), NSPP_OK);
    for (int i = 0; i < m->n_obstacles; i++)
        assert_int_equal(nspp_grid_add_polygon(&grid, NSPP_LAYER_STATIC, m->obstacles[i].v, m->obstacles[i].n,
                                               grid_clear()),
                         NSPP_OK);
}

/* Oracle: exact clearance of a segment, sampled every 0.25 px against polygons,
 * boundary and disks (in double). */
static double sample_clearance(const nspp_map *m, const nspp_disk *disks, int nd, nspp_point a, nspp_point b)
{
    double len = hypot((double)(b.x - a.x), (double)(b.y - a.y));
    int steps = (int)(len * 4) + 1;
    double best = 1e30;
    for (int k = 0; k <= steps; k++) {
        double t = (double)k / steps;
        nspp_vec p = {(float)(a.x + t * (b.x - a.x)), (float)(a.y + t * (b.y - a.y))};
        double c = nspp_gvd_static_clearance(m, p) - (R_ROBOT + MARGIN);
        for (int j = 0; j < nd; j++) {
            double dd = hypot(p.x - disks[j].c.x, p.y - disks[j].c.y) - (disks[j].r + R_ROBOT + MARGIN);
            if (dd < c)
                c = dd;
        }
        if (c < best)
            best = c;
    }
    return best;
}

/* ---------------------------------------------------------------- brute-force Voronoi */

#define BF_SITES 80
#define BF_V 400
#define BF_E 600
typedef struct bf {
    int n_sites;
    nspp_point site[BF_SITES];
    int nv, ne;
    nspp_vec v[BF_V];
    double vr[BF_V];
    nspp_voronoi_edge e[BF_E]; /* vertex[]: ends, site[]: the pair */
} bf;
static bf diag;

static double d2(nspp_point s, double x, double y)
{
    return (s.x - x) * (s.x - x) + (s.y - y) * (s.y - y);
}

/* Vertices: empty circumcircles of site triples; edges: consecutive vertices on a
 * pair's bisector whose midpoint is nearest to that pair. Rays are left out. */
static void bf_build(bf *b)
{
    b->nv = b->ne = 0;
    const int n = b->n_sites;
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++)
            for (int k = j + 1; k < n; k++) {
                double ax = b->site[i].x, ay = b->site[i].y, bx = b->site[j].x, by = b->site[j].y;
                double cx = b->site[k].x, cy = b->site[k].y;
                double dd = 2 * (ax * (by - cy) + bx * (cy - ay) + cx * (ay - by));
                if (fabs(dd) < 1e-9)
                    continue;
                double ux = ((ax * ax + ay * ay) * (by - cy) + (bx * bx + by * by) * (cy - ay) + (cx * cx + cy * cy) * (ay - by)) / dd;
                double uy = ((ax * ax + ay * ay) * (cx - bx) + (bx * bx + by * by) * (ax - cx) + (cx * cx + cy * cy) * (bx - ax)) / dd;
                double r2 = d2(b->site[i], ux, uy);
                int empty = 1;
                for (int m = 0; m < n && empty; m++)
                    if (d2(b->site[m], ux, uy) < r2 * (1 - 1e-9))
                        empty = 0;
                if (!empty)
                    continue;
                int dup = 0;
                for (int q = 0; q < b->nv; q++)
                    if (fabs(b->v[q].x - ux) < 1e-3 && fabs(b->v[q].y - uy) < 1e-3)
                        dup = 1;
                if (!dup && b->nv < BF_V) {
                    b->v[b->nv].x = (float)ux;
                    b->v[b->nv].y = (float)uy;
                    b->vr[b->nv++] = r2;
                }
            }
    for (int i = 0; i < n; i++)
        for (int j = i + 1; j < n; j++) {
            int on[BF_V], m = 0;
            double t[BF_V];
            double dx = b->site[j].y - b->site[i].y, dy = -(b->site[j].x - b->site[i].x);
            for (int q = 0; q < b->nv; q++) {
                double di = d2(b->site[i], b->v[q].x, b->v[q].y), dj = d2(b->site[j], b->v[q].x, b->v[q].y);
                if (fabs(di - b->vr[q]) < 1e-3 * (1 + b->vr[q]) && fabs(dj - b->vr[q]) < 1e-3 * (1 + b->vr[q])) {
                    on[m] = q;
                    t[m++] = b->v[q].x * dx + b->v[q].y * dy;
                }
            }
            for (int x = 0; x < m; x++)
                for (int y = x + 1; y < m; y++)
                    if (t[y] < t[x]) {
                        double tt = t[x]; t[x] = t[y]; t[y] = tt;
                        int oo = on[x]; on[x] = on[y]; on[y] = oo;
                    }
            for (int x = 0; x + 1 < m; x++) {
                double mx = 0.5 * (b->v[on[x]].x + b->v[on[x + 1]].x), my = 0.5 * (b->v[on[x]].y + b->v[on[x + 1]].y);
                double r = d2(b->site[i], mx, my);
                int ok = 1;
                for (int s = 0; s < n && ok; s++)
                    if (s != i && s != j && d2(b->site[s], mx, my) < r * (1 - 1e-9))
                        ok = 0;
                if (ok && b->ne < BF_E) {
                    b->e[b->ne].vertex[0] = (nspp_vor_index)on[x];
                    b->e[b->ne].vertex[1] = (nspp_vor_index)on[x + 1];
                    b->e[b->ne].site[0] = (nspp_vor_index)i;
                    b->e[b->ne].site[1] = (nspp_vor_index)j;
                    b->ne++;
                }
            }
        }
}

static nspp_diagram bf_diagram(const bf *b)
{
    nspp_diagram d = {b->nv, b->ne, b->v, b->e, NULL, NULL};
    return d;
}

/* ---------------------------------------------------------------- tests */

static void test_gvd_sites_square_on_dilated_outline(void **state)
{
    (void)state;
    nspp_polygon poly = {square, 4};
    nspp_map m = make_map(&poly, 1);
    nspp_point sites[128];
    int n = 0;
    const float dist = 25.0f;
    assert_int_equal(nspp_gvd_sites_static(&m, dist, 40.0f, 80.0f, sites, 128, &n), NSPP_OK);
    /* 4 corners + 4 edges * (ceil(100 / 40) - 1) = 12 obstacle sites first. */
    for (int i = 0; i < 12; i++) {
        float d = nspp_geom_dist_point_polygon(nspp_vec_of(sites[i]), square, 4);
        assert_true(fabsf(d - dist) <= 0.75f);
    }
    /* Boundary: inner rectangle side 830, 4 corners + 4 * (ceil(830 / 80) - 1) = 44. */
    assert_int_equal(n, 12 + 44);
    for (int i = 12; i < n; i++) {
        nspp_vec v = nspp_vec_of(sites[i]);
        float c = fminf(fminf(v.x, 880.0f - v.x), fminf(v.y, 880.0f - v.y));
        assert_true(fabsf(c - dist) <= 0.5f);
    }
}

static void test_gvd_sites_concave_corner_is_mitre_point(void **state)
{
    (void)state;
    nspp_polygon poly = {ell, 6};
    nspp_map m = make_map(&poly, 1);
    nspp_point sites[128];
    int n = 0;
    const float dist = 25.0f;
    assert_int_equal(nspp_gvd_sites_static(&m, dist, 40.0f, 80.0f, sites, 128, &n), NSPP_OK);
    int found = 0;
    for (int i = 0; i < n; i++) {
        nspp_vec v = nspp_vec_of(sites[i]);
        float d = nspp_geom_dist_point_polygon(v, ell, 6);
        if (i < 20)
            assert_true(d >= dist - 0.75f); /* every obstacle site outside the dilation */
        if (sites[i].x == 325 && sites[i].y == 225)
            found = 1; /* reflex vertex (300, 200) -> mitre point (325, 225) */
    }
    assert_true(found);
}

static void test_gvd_sites_capacity_exact_fit_and_one_over(void **state)
{
    (void)state;
    nspp_polygon poly = {square, 4};
    nspp_map m = make_map(&poly, 1);
    nspp_point sites[128];
    int n = 0;
    assert_int_equal(nspp_gvd_sites_static(&m, 25.0f, 40.0f, 80.0f, sites, 128, &n), NSPP_OK);
    const int need = n;
    n = 0;
    assert_int_equal(nspp_gvd_sites_static(&m, 25.0f, 40.0f, 80.0f, sites, need, &n), NSPP_OK);
    assert_int_equal(n, need);
    n = 0;
    assert_int_equal(nspp_gvd_sites_static(&m, 25.0f, 40.0f, 80.0f, sites, need - 1, &n), NSPP_ERR_CAPACITY);
    assert_int_equal(n, need); /* the count needed, not the count that fitted */
    n = 0;
    assert_int_equal(nspp_gvd_sites_static(&m, 25.0f, 0.0f, 80.0f, sites, 128, &n), NSPP_ERR_INVALID);
}

/* A robot radius of 1e-9 px made the edge spacing (one diameter) so small that the
 * number of extra corners, ceil(len / spacing), overflowed int32 in the conversion and
 * the capacity check never ran (a radius of 1e-5 was refused, 1e-9 ran). The count is
 * now compared in float first. Under the test build's -fsanitize=float-cast-overflow
 * the old code also aborts. */
static void test_gvd_regress_tiny_spacing_is_capacity(void **state)
{
    (void)state;
    nspp_polygon poly = {square, 4};
    nspp_map m = make_map(&poly, 1);
    nspp_point sites[128];
    const float tiny[3] = {2e-5f, 2e-9f, 2e-40f};
    for (int t = 0; t < 3; t++) {
        int n = 0;
        assert_int_equal(nspp_gvd_sites_static(&m, 25.0f, tiny[t], 80.0f, sites, 128, &n), NSPP_ERR_CAPACITY);
        assert_int_equal(n, INT32_MAX); /* more than can be counted (gvd.h) */
        n = 0;
        nspp_map none = make_map(NULL, 0); /* boundary edges alone */
        assert_int_equal(nspp_gvd_sites_static(&none, 25.0f, 40.0f, tiny[t], sites, 128, &n), NSPP_ERR_CAPACITY);
        n = 0;
        nspp_map circle = make_map(NULL, 0);
        circle.shape = NSPP_WORLD_CIRCLE;
        assert_int_equal(nspp_gvd_sites_static(&circle, 25.0f, 40.0f, tiny[t], sites, 128, &n), NSPP_ERR_CAPACITY);
    }
    /* An offset no float point of the map can take: refused, not rounded. */
    int n = 0;
    assert_int_equal(nspp_gvd_sites_static(&m, INFINITY, 40.0f, 80.0f, sites, 128, &n), NSPP_ERR_INVALID);
    /* Disk rings far outside any int32 coordinate: dropped like any ring outside the
     * bounds (the rounding would overflow). */
    nspp_disk far[2] = {{{1e30f, 100.0f}, 20.0f}, {{100.0f, -3e9f}, 1e20f}};
    nspp_rect b = {0, 0, 880, 880};
    n = 0;
    assert_int_equal(nspp_gvd_sites_disks(far, 2, 22.0f, 8, b, sites, 32, &n), NSPP_OK);
    assert_int_equal(n, 0);
}

static void test_gvd_sites_disks_ring_and_bounds(void **state)
{
    (void)state;
    nspp_disk d[2] = {{{100.0f, 100.0f}, 20.0f}, {{5.0f, 400.0f}, 20.0f}};
    nspp_point sites[32];
    int n = 0;
    nspp_rect b = {0, 0, 880, 880};
    assert_int_equal(nspp_gvd_sites_disks(d, 1, 22.0f, 8, b, sites, 32, &n), NSPP_OK);
    assert_int_equal(n, 8);
    for (int i = 0; i < n; i++)
        assert_true(fabs(hypot(sites[i].x - 100.0, sites[i].y - 100.0) - 42.0) <= 0.75);
    n = 0;
    assert_int_equal(nspp_gvd_sites_disks(d + 1, 1, 22.0f, 8, b, sites, 32, &n), NSPP_OK);
    assert_true(n < 8); /* the ring sticks out of the world on the left */
    n = 0;
    assert_int_equal(nspp_gvd_sites_disks(d, 2, 22.0f, 8, b, sites, 8, &n), NSPP_ERR_CAPACITY);
    nspp_disk bad = {{NAN, 0.0f}, 1.0f};
    n = 0;
    assert_int_equal(nspp_gvd_sites_disks(&bad, 1, 22.0f, 8, b, sites, 32, &n), NSPP_ERR_INVALID);
}

static void test_gvd_space_disk_exact_and_escape(void **state)
{
    (void)state;
    nspp_map m = make_map(NULL, 0);
    build_grid(&m);
    nspp_disk d = {{400.0f, 400.0f}, 20.0f}; /* dilated radius 42 */
    nspp_gvd_space s;
    nspp_point start = {100, 100}, goal = {700, 700};
    nspp_gvd_space_init(&s, &m, &grid, &d, 1, R_ROBOT + MARGIN, start, goal);
    assert_false(nspp_gvd_segment_free(&s, (nspp_point){300, 441}, (nspp_point){500, 441}));
    assert_true(nspp_gvd_segment_free(&s, (nspp_point){300, 443}, (nspp_point){500, 443}));
    /* Start inside the dilated disk: leaving is allowed, approaching is not. */
    nspp_point in = {430, 400};
    nspp_gvd_space_init(&s, &m, &grid, &d, 1, R_ROBOT + MARGIN, in, goal);
    assert_true(s.start_inside == 1);
    assert_true(nspp_gvd_segment_free(&s, in, (nspp_point){600, 400}));
    assert_true(nspp_gvd_segment_free(&s, in, (nspp_point){430, 600})); /* tangential start */
    assert_false(nspp_gvd_segment_free(&s, in, (nspp_point){300, 400}));
    /* The same segment from another point gets no escape. */
    assert_false(nspp_gvd_segment_free(&s, (nspp_point){431, 400}, (nspp_point){600, 400}));
}

static void test_gvd_space_slack_start_checked_exactly(void **state)
{
    (void)state;
    nspp_polygon poly = {square, 4};
    nspp_map m = make_map(&poly, 1);
    build_grid(&m);
    /* 23 px right of the square: exact clearance 23 >= 22, but the cell is blocked. */
    nspp_point start = {523, 450}, goal = {800, 450};
    assert_false(nspp_grid_point_free(&grid, start));
    nspp_gvd_space s;
    nspp_gvd_space_init(&s, &m, &grid, NULL, 0, R_ROBOT + MARGIN, start, goal);
    assert_true(s.start_slack);
    assert_true(nspp_gvd_segment_free(&s, start, goal));
    assert_true(nspp_gvd_segment_free(&s, start, (nspp_point){523, 700}));  /* along the wall */
    assert_false(nspp_gvd_segment_free(&s, start, (nspp_point){515, 700})); /* closer than 22 */
    /* The grid alone would refuse it. */
    assert_false(nspp_grid_segment_free(&grid, start, goal));
}

static void random_sites(bf *b, const nspp_map *m, uint32_t seed, int n)
{
    b->n_sites = 0;
    for (int i = 0; i < n; i++) {
        seed = seed * 1664525u + 1013904223u;
        int x = 20 + (int)((seed >> 8) % 840);
        seed = seed * 1664525u + 1013904223u;
        int y = 20 + (int)((seed >> 8) % 840);
        b->site[b->n_sites].x = x;
        b->site[b->n_sites].y = y;
        b->n_sites++;
    }
    (void)m;
}

static void test_gvd_build_keeps_exactly_the_free_edges(void **state)
{
    (void)state;
    nspp_polygon polys[2] = {{square, 4}, {ell, 6}};
    nspp_map m = make_map(polys, 2);
    build_grid(&m);
    nspp_disk disk = {{650.0f, 250.0f}, 25.0f};
    for (int trial = 0; trial < 3; trial++) {
        random_sites(&diag, &m, 99u + (uint32_t)trial, 60);
        bf_build(&diag);
        assert_true(diag.ne > 50);
        nspp_diagram dg = bf_diagram(&diag);
        nspp_gvd_space s;
        nspp_gvd_space_init(&s, &m, &grid, &disk, 1, R_ROBOT + MARGIN, (nspp_point){60, 60}, (nspp_point){820, 820});
        int kept = 0;
        assert_int_equal(nspp_gvd_build(&graph, &s, &dg, nav, scratch, &kept), NSPP_OK);
        assert_int_equal(graph.n_nodes, diag.nv);
        assert_int_equal(graph.n_links, kept);
        assert_true(kept > 5 && kept < diag.ne);
        int e = 0;
        for (int k = 0; k < diag.ne; k++) {
            nspp_point a = graph.pt[diag.e[k].vertex[0]], b = graph.pt[diag.e[k].vertex[1]];
            int is_kept = e < graph.n_links && (int)graph.link[e][0] == diag.e[k].vertex[0] && (int)graph.link[e][1] == diag.e[k].vertex[1];
            if (is_kept) {
                e++;
                /* Independent oracle: the kept link keeps the clearance. */
                assert_true(sample_clearance(&m, &disk, 1, a, b) >= -1e-3);
                assert_true(((nav[diag.e[k].vertex[0] >> 5] >> (diag.e[k].vertex[0] & 31)) & 1u) != 0);
            } else {
                assert_false(nspp_gvd_segment_free(&s, a, b));
            }
        }
        assert_int_equal(e, kept);
    }
}

#if NSPP_GVD_NARROW_GAPS
/* docs/paper.md#narrow-gaps: two blocks 60 px apart leave a gap the grid's half-cell slack
 * narrows to ~10 px (cells decide, so some x in it is blocked) while the exact free band
 * is x in [422, 438]. A chain of three vertices at x down the gap: kept exactly when x is
 * radius + margin clear (boundary: 422 kept, 421 not), never without the switch, never
 * through a disk. */
static int narrow_chain(const nspp_map *m, int x, bool narrow, const nspp_disk *disk, int nd)
{
    static const nspp_voronoi_edge e[2] = {{{0, 1}, {0, 1}}, {{0, 1}, {1, 2}}};
    const nspp_vec v[3] = {{(float)x, 250.0f}, {(float)x, 400.0f}, {(float)x, 550.0f}};
    const nspp_diagram dg = {3, 2, v, e, NULL, NULL};
    nspp_gvd_space s;
    nspp_gvd_space_init(&s, m, &grid, disk, nd, R_ROBOT + MARGIN, (nspp_point){60, 60}, (nspp_point){820, 820});
    s.narrow_gaps = narrow;
    int kept = -1;
    assert_int_equal(nspp_gvd_build(&graph, &s, &dg, nav, scratch, &kept), NSPP_OK);
    for (int k = 0; k < graph.n_links; k++) /* oracle: every kept link keeps the clearance */
        assert_true(sample_clearance(m, disk, nd, graph.pt[graph.link[k][0]], graph.pt[graph.link[k][1]]) >= -1e-3);
    if (kept == 2 && narrow) {
        /* Sight tests near the kept pieces are exact: down the gap free, across a block not. */
        assert_true(nspp_gvd_segment_free(&s, (nspp_point){x, 260}, (nspp_point){x, 540}));
        assert_false(nspp_gvd_segment_free(&s, (nspp_point){350, 260}, (nspp_point){350, 540}));
        assert_false(nspp_gvd_segment_free(&s, (nspp_point){x, 260}, (nspp_point){x < 430 ? x - 5 : x + 5, 540}));
    }
    return kept;
}

static void test_gvd_narrow_gaps_keep_exactly_clear_pieces(void **state)
{
    (void)state;
    static const nspp_point left[4] = {{300, 300}, {400, 300}, {400, 500}, {300, 500}};
    static const nspp_point right[4] = {{460, 300}, {560, 300}, {560, 500}, {460, 500}};
    nspp_polygon polys[2] = {{left, 4}, {right, 4}};
    nspp_map m = make_map(polys, 2);
    build_grid(&m);
    /* The grid closes the chain at 423 (23 px clear, < 24.83 of the grid's dilation). */
    assert_false(nspp_grid_point_free(&grid, (nspp_point){423, 400}));
    assert_int_equal(narrow_chain(&m, 423, false, NULL, 0), 0);
    assert_int_equal(narrow_chain(&m, 423, true, NULL, 0), 2);
    assert_int_equal(narrow_chain(&m, 422, true, NULL, 0), 2); /* exactly 22 px: kept */
    assert_int_equal(narrow_chain(&m, 421, true, NULL, 0), 0); /* 21 px: not */
    assert_int_equal(narrow_chain(&m, 438, true, NULL, 0), 2);
    assert_int_equal(narrow_chain(&m, 439, true, NULL, 0), 0);
    /* A disk in the gap still blocks it. */
    const nspp_disk d = {{430.0f, 470.0f}, 5.0f};
    assert_int_equal(narrow_chain(&m, 423, true, &d, 1), 1);
}
#endif

static void test_gvd_attach_links_visible_points_and_capacity(void **state)
{
    (void)state;
    nspp_polygon poly = {square, 4};
    nspp_map m = make_map(&poly, 1);
    build_grid(&m);
    random_sites(&diag, &m, 7u, 50);
    nspp_point start = {100, 700};
    diag.site[diag.n_sites++] = start; /* own site */
    bf_build(&diag);
    nspp_diagram dg = bf_diagram(&diag);
    nspp_gvd_space s;
    nspp_gvd_space_init(&s, &m, &grid, NULL, 0, R_ROBOT + MARGIN, start, (nspp_point){800, 100});
    int kept = 0;
    assert_int_equal(nspp_gvd_build(&graph, &s, &dg, nav, scratch, &kept), NSPP_OK);
    assert_int_equal(nspp_graph_add_node(&graph, start), NSPP_OK);
    const int node = graph.n_nodes - 1;
    int na = 0;
    assert_int_equal(nspp_gvd_attach(&graph, &s, &dg, nav, scratch, node, diag.n_sites - 1, false, 120.0f, 64, &na),
                     NSPP_OK);
    assert_true(na >= 1);
    assert_int_equal(graph.n_links, kept + na);
    for (int e = kept; e < graph.n_links; e++) {
        assert_int_equal(graph.link[e][0], node);
        assert_true(sample_clearance(&m, NULL, 0, start, graph.pt[graph.link[e][1]]) >= -1e-3);
    }
    /* One fewer allowed link than visible points: capacity. */
    if (na > 1) {
        graph.n_links = kept;
        int nb = 0;
        assert_int_equal(nspp_gvd_attach(&graph, &s, &dg, nav, scratch, node, diag.n_sites - 1, false, 120.0f, na - 1, &nb),
                         NSPP_ERR_CAPACITY);
    }
    /* A node walled in by a disk sees nothing. */
    nspp_disk wall = {{100.0f, 700.0f}, 300.0f};
    nspp_gvd_space_init(&s, &m, &grid, &wall, 1, R_ROBOT + MARGIN, (nspp_point){0, 0}, (nspp_point){800, 100});
    graph.n_links = kept;
    assert_int_equal(nspp_gvd_attach(&graph, &s, &dg, nav, scratch, node, -1, false, 120.0f, 64, &na), NSPP_ERR_NO_PATH);
    assert_int_equal(na, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_gvd_sites_square_on_dilated_outline),
        cmocka_unit_test(test_gvd_sites_concave_corner_is_mitre_point),
        cmocka_unit_test(test_gvd_sites_capacity_exact_fit_and_one_over),
        cmocka_unit_test(test_gvd_regress_tiny_spacing_is_capacity),
        cmocka_unit_test(test_gvd_sites_disks_ring_and_bounds),
        cmocka_unit_test(test_gvd_space_disk_exact_and_escape),
        cmocka_unit_test(test_gvd_space_slack_start_checked_exactly),
        cmocka_unit_test(test_gvd_build_keeps_exactly_the_free_edges),
        cmocka_unit_test(test_gvd_attach_links_visible_points_and_capacity),
#if NSPP_GVD_NARROW_GAPS
        cmocka_unit_test(test_gvd_narrow_gaps_keep_exactly_clear_pieces),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
