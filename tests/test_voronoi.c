/* Voronoi tests: a brute-force oracle (in double) runs after every build.
 *
 * Also built for the Cortex-M4F (tests/check.h; make firmware-test): test_voronoi with
 * config.h's defaults and test_voronoi_fwcfg at the firmware's capacities
 * (NSPP_VORONOI_WIDE 0, NSPP_VORONOI_CELLS 0: no cells, so the oracle checks what the
 * diagram has without them). On the emulated target nearly all the time goes to the
 * oracle's nearest-site search in soft double, so there it samples each edge at its
 * ends and middle, and the random and repeated inputs are fewer (REPS); the input
 * families and sizes are the host's. */
#include "check.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <nspp/voronoi.h>

#include "data/voronoi_regress.h"

/* On the emulated target, k repetitions where the host runs `host`. */
#define REPS(host, k) (CHECK_ON_TARGET ? (k) : (host))
/* n sites, or the capacity when that is smaller (the firmware's is 224); on the target
 * at most 256 outside the capacity test. */
#define SITES_MAX (CHECK_ON_TARGET && NSPP_MAX_SITES > 256 ? 256 : NSPP_MAX_SITES)
#define CAP(n) ((n) < SITES_MAX ? (n) : SITES_MAX)

static nspp_voronoi vd, vd2;
static nspp_point pts[NSPP_MAX_SITES + 8];

/* ------------------------------------------------------------------ helpers */

static uint64_t rng_state;
static void rng_seed(uint64_t s) { rng_state = s * 0x9E3779B97F4A7C15ull + 1; }
static uint32_t rng_next(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (uint32_t)(rng_state >> 11);
}
static int32_t rng_range(int32_t lo, int32_t hi) { return lo + (int32_t)(rng_next() % (uint32_t)(hi - lo + 1)); }

static double dist(double ax, double ay, nspp_point p)
{
    const double dx = ax - p.x, dy = ay - p.y;
    return sqrt(dx * dx + dy * dy);
}

/* The distance to the nearest site: one square root of the least square (sqrt is
 * monotonic and correctly rounded, so this is the least of the distances). */
static double nearest(const nspp_point *p, int n, double x, double y)
{
    double best = INFINITY;
    for (int i = 0; i < n; i++) {
        const double dx = x - p[i].x, dy = y - p[i].y, d2 = dx * dx + dy * dy;
        if (d2 < best)
            best = d2;
    }
    return sqrt(best);
}

static int failures;
#define CHECK(cond, ...)                                   \
    do {                                                   \
        if (!(cond)) {                                     \
            if (failures++ < 10) {                         \
                fprintf(stderr, "oracle: %s: ", #cond);    \
                fprintf(stderr, __VA_ARGS__);              \
                fprintf(stderr, "\n");                     \
            }                                              \
        }                                                  \
    } while (0)

/* Full check of a successful build. Returns the number of broken properties. */
static int oracle(const nspp_voronoi *v, const nspp_point *p, int n, nspp_rect b)
{
    failures = 0;
    double span = (double)(b.x1 - b.x0) + (double)(b.y1 - b.y0);
    double mag = fabs((double)b.x0) + fabs((double)b.x1) + fabs((double)b.y0) + fabs((double)b.y1);
    const double tol = 4e-6 * (mag + span) + 1e-4;
    CHECK(v->n_sites == n, "n_sites %d", v->n_sites);
    /* Duplicates and unique sites. */
    int m = 0;
    for (int i = 0; i < n; i++) {
        const int r = v->site_rep[i];
        CHECK(r >= 0 && r <= i, "rep %d of %d", r, i);
        if (r == i)
            m++;
        else
            CHECK(p[r].x == p[i].x && p[r].y == p[i].y && v->site_rep[r] == r, "rep of %d", i);
    }
    CHECK(v->n_duplicates == n - m, "duplicates %d vs %d", v->n_duplicates, n - m);
    if (n == 0)
        return failures;
    const int ne = v->n_edges + v->n_border_edges;
    /* Vertices: inside the bounds, distinct. */
    for (int i = 0; i < v->n_vertices; i++) {
        const nspp_vec q = v->vertices[i];
        CHECK(q.x >= b.x0 && q.x <= b.x1 && q.y >= b.y0 && q.y <= b.y1, "vertex %d (%g, %g) outside", i, (double)q.x,
              (double)q.y);
        const int on = q.x == b.x0 || q.x == b.x1 || q.y == b.y0 || q.y == b.y1;
        if (v->vertex_flags[i] & NSPP_VORONOI_VERTEX_BORDER)
            CHECK(on, "border vertex %d (%g, %g) not on bounds", i, (double)q.x, (double)q.y);
    }
    /* Edges: valid indices, equidistant from their sites, which are nearest. */
    for (int e = 0; e < ne; e++) {
        const nspp_voronoi_edge *E = &v->edges[e];
        CHECK(E->vertex[0] >= 0 && E->vertex[0] < v->n_vertices && E->vertex[1] >= 0 && E->vertex[1] < v->n_vertices,
              "edge %d vertices", e);
        if (failures)
            return failures;
        CHECK(E->vertex[0] != E->vertex[1], "edge %d is a loop", e);
        const nspp_vec a = v->vertices[E->vertex[0]], c = v->vertices[E->vertex[1]];
        if (e >= v->n_edges) {
            CHECK(E->site[1] == NSPP_VORONOI_NONE && E->site[0] >= 0 && E->site[0] < n, "border edge %d sites", e);
            CHECK((a.x == c.x && (a.x == b.x0 || a.x == b.x1)) || (a.y == c.y && (a.y == b.y0 || a.y == b.y1)),
                  "border edge %d not on a side", e);
            const double mx = 0.5 * ((double)a.x + c.x), my = 0.5 * ((double)a.y + c.y);
            CHECK(fabs(dist(mx, my, p[E->site[0]]) - nearest(p, n, mx, my)) <= tol, "border edge %d cell", e);
            continue;
        }
        const int s0 = E->site[0], s1 = E->site[1];
        CHECK(s0 >= 0 && s0 < n && s1 >= 0 && s1 < n && s0 != s1, "edge %d sites %d %d", e, s0, s1);
        if (failures)
            return failures;
        CHECK(v->site_rep[s0] == s0 && v->site_rep[s1] == s1, "edge %d uses a duplicate", e);
        for (int k = 0; k <= 4; k += CHECK_ON_TARGET ? 2 : 1) { /* emulated target: ends and middle */
            const double t = k / 4.0;
            const double x = a.x + t * ((double)c.x - a.x), y = a.y + t * ((double)c.y - a.y);
            const double d0 = dist(x, y, p[s0]), d1 = dist(x, y, p[s1]), dn = nearest(p, n, x, y);
            CHECK(fabs(d0 - d1) <= tol && d0 - dn <= tol, "edge %d (%d,%d) at t=%.2f: %.6f %.6f nearest %.6f", e, s0,
                  s1, t, d0, d1, dn);
        }
    }
    /* Vertices of degree > 3 are single: no two vertices at one position. */
    for (int i = 0; i < v->n_vertices && v->n_vertices < 5000; i++)
        for (int j = i + 1; j < v->n_vertices; j++)
            CHECK(v->vertices[i].x != v->vertices[j].x || v->vertices[i].y != v->vertices[j].y,
                  "vertices %d and %d coincide at (%g, %g)", i, j, (double)v->vertices[i].x, (double)v->vertices[i].y);
#if NSPP_VORONOI_CELLS
    /* Euler: V - E + F = 2 with F = cells + outer face (the clipped graph is connected). */
    CHECK(v->n_vertices - ne + m + 1 == 2, "Euler V=%d E=%d F=%d", v->n_vertices, ne, m + 1);
    /* Cells: closed, counter-clockwise (y up), containing their site, tiling the box. */
    double area = 0.0;
    CHECK(v->cell_start[0] == 0, "cell_start[0]");
    for (int i = 0; i < n; i++) {
        const nspp_vor_index *ce;
        const int k = nspp_voronoi_cell(v, i, &ce);
        if (v->site_rep[i] != i) {
            CHECK(k == 0, "duplicate %d has a cell", i);
            continue;
        }
        CHECK(k >= 3, "cell %d has %d edges", i, k);
        if (k < 3)
            continue;
        double cell_area = 0.0;
        int prev_v = -1;
        for (int j = 0; j < k; j++) {
            const nspp_voronoi_edge *E = &v->edges[ce[j]], *F = &v->edges[ce[(j + 1) % k]];
            CHECK(E->site[0] == i || E->site[1] == i, "cell %d lists foreign edge %d", i, ce[j]);
            int shared = -1;
            for (int x = 0; x < 2; x++)
                for (int y = 0; y < 2; y++)
                    if (E->vertex[x] == F->vertex[y])
                        shared = E->vertex[x];
            CHECK(shared >= 0, "cell %d: edges %d and %d not consecutive", i, ce[j], ce[(j + 1) % k]);
            if (shared < 0)
                break;
            if (prev_v >= 0) {
                const nspp_vec a = v->vertices[prev_v], c = v->vertices[shared];
                cell_area += 0.5 * ((double)a.x * c.y - (double)c.x * a.y);
                /* Convex cell around its site: the site is left of (or on) every side. */
                const double cr = ((double)c.x - a.x) * ((double)p[i].y - a.y) - ((double)c.y - a.y) * ((double)p[i].x - a.x);
                const double len = hypot((double)c.x - a.x, (double)c.y - a.y);
                CHECK(cr >= -tol * (len + 1.0), "cell %d: site right of a side (%g)", i, cr);
            }
            if (j == 0) {
                const int first = E->vertex[0] == shared ? E->vertex[1] : E->vertex[0];
                const nspp_vec a = v->vertices[first], c = v->vertices[shared];
                cell_area += 0.5 * ((double)a.x * c.y - (double)c.x * a.y);
            }
            prev_v = shared;
        }
        CHECK(cell_area > 0.0, "cell %d area %g (orientation)", i, cell_area);
        area += cell_area;
    }
    const double box = ((double)b.x1 - b.x0) * ((double)b.y1 - b.y0);
    CHECK(fabs(area - box) <= 1e-4 * box, "cells cover %.6g of %.6g", area, box);
#else
    /* No cells: no border edges and no corner vertices; every vertex ends an edge. With
     * the perimeter between the B vertices on the bounds (and the 4 corners) the graph
     * would be the cells' one, so Euler reads V - E - B + m = 1. */
    CHECK(v->n_border_edges == 0, "%d border edges without cells", v->n_border_edges);
    int on_bounds = 0;
    for (int i = 0; i < v->n_vertices; i++) {
        CHECK(!(v->vertex_flags[i] & NSPP_VORONOI_VERTEX_CORNER), "corner vertex %d without cells", i);
        on_bounds += (v->vertex_flags[i] & NSPP_VORONOI_VERTEX_BORDER) != 0;
        int used = 0;
        for (int e = 0; e < v->n_edges && !used; e++)
            used = v->edges[e].vertex[0] == i || v->edges[e].vertex[1] == i;
        CHECK(used, "vertex %d ends no edge", i);
    }
    CHECK(v->n_vertices - v->n_edges - on_bounds + m == 1, "Euler V=%d E=%d B=%d cells %d", v->n_vertices,
          v->n_edges, on_bounds, m);
#endif
    if (failures)
        fprintf(stderr, "oracle: %d failures (n=%d, V=%d, E=%d+%d)\n", failures, n, v->n_vertices, v->n_edges,
                v->n_border_edges);
    return failures;
}

/* Largest extent of the sites in x or y. */
static int64_t site_span(const nspp_point *p, int n)
{
    int64_t lo[2] = {INT64_MAX, INT64_MAX}, hi[2] = {INT64_MIN, INT64_MIN}, m = 0;
    for (int i = 0; i < n; i++)
        for (int k = 0; k < 2; k++) {
            const int64_t c = k ? p[i].y : p[i].x;
            lo[k] = c < lo[k] ? c : lo[k];
            hi[k] = c > hi[k] ? c : hi[k];
            m = hi[k] - lo[k] > m ? hi[k] - lo[k] : m;
        }
    return m;
}

static void build_and_check(const nspp_point *p, int n, nspp_rect b)
{
    if (site_span(p, n) > NSPP_VORONOI_SPAN_LIMIT) { /* builds without NSPP_VORONOI_INT128 */
        assert_int_equal(nspp_voronoi_build(&vd, p, n, b), NSPP_ERR_RANGE);
        return;
    }
    const nspp_status st = nspp_voronoi_build(&vd, p, n, b);
    if (st != NSPP_OK)
        fprintf(stderr, "build: %s (n=%d)\n", nspp_status_str(st), n);
    assert_int_equal(st, NSPP_OK);
    assert_int_equal(oracle(&vd, p, n, b), 0);
}

static int interior_vertices(const nspp_voronoi *v)
{
    int k = 0;
    for (int i = 0; i < v->n_vertices; i++)
        if (!(v->vertex_flags[i] & NSPP_VORONOI_VERTEX_BORDER))
            k++;
    return k;
}

static const nspp_rect box880 = {0, 0, 880, 880};

/* ------------------------------------------------------------------ tests */

static void test_voronoi_small_cases(void **state)
{
    (void)state;
    build_and_check(pts, 0, box880);
    assert_int_equal(vd.n_edges, 0);
    pts[0] = (nspp_point){440, 440};
    build_and_check(pts, 1, box880);
    assert_int_equal(vd.n_border_edges, NSPP_VORONOI_CELLS ? 4 : 0);
    pts[1] = (nspp_point){100, 700};
    build_and_check(pts, 2, box880);
    assert_int_equal(vd.n_edges, 1);
    pts[2] = (nspp_point){700, 100};
    build_and_check(pts, 3, box880);
    pts[0] = (nspp_point){200, 200};
    pts[1] = (nspp_point){600, 200};
    pts[2] = (nspp_point){400, 600};
    build_and_check(pts, 3, box880);
    assert_int_equal(interior_vertices(&vd), 1);
    assert_int_equal(vd.n_edges, 3);
    /* Vertex outside the bounds: two edges only. */
    pts[0] = (nspp_point){440, 440};
    pts[1] = (nspp_point){100, 700};
    pts[2] = (nspp_point){800, 300};
    build_and_check(pts, 3, box880);
    assert_int_equal(interior_vertices(&vd), 0);
    assert_int_equal(vd.n_edges, 2);
}

static void test_voronoi_uniform_random(void **state)
{
    (void)state;
    static const int sizes[] = {3, 4, 5, 7, 10, 20, 50, 100, 200, 512};
    for (int s = 0; s < (int)(sizeof sizes / sizeof sizes[0]); s++) {
        for (int rep = 0; rep < (sizes[s] < 100 ? REPS(20, 4) : REPS(3, 1)); rep++) {
            rng_seed((uint64_t)(1000 * s + rep));
            const int n = CAP(sizes[s]);
            for (int i = 0; i < n; i++)
                pts[i] = (nspp_point){rng_range(0, 880), rng_range(0, 880)};
            build_and_check(pts, n, box880);
        }
    }
}

static void test_voronoi_small_box_many_ties(void **state)
{
    (void)state;
    /* Coordinates 0..8: duplicates, collinear and co-circular everywhere. */
    const nspp_rect b = {0, 0, 8, 8};
    for (int rep = 0; rep < REPS(300, 60); rep++) {
        rng_seed((uint64_t)(77 + rep));
        const int n = 3 + rep % 40;
        for (int i = 0; i < n; i++)
            pts[i] = (nspp_point){rng_range(0, 8), rng_range(0, 8)};
        build_and_check(pts, n, b);
    }
}

#if NSPP_VORONOI_CHECKS /* the test knobs (src/voronoi_internal.h) */
extern int nspp_voronoi_test_whole_rows;
extern int nspp_voronoi_test_no_hints, nspp_voronoi_test_max_height, nspp_voronoi_test_towers;
extern long nspp_voronoi_test_find_steps;

/* The last build's vertices and edges, for a rebuild (with a test knob) that must give
 * them again bit for bit. */
static nspp_vec snap_v[6 * NSPP_MAX_SITES];
static nspp_voronoi_edge snap_e[9 * NSPP_MAX_SITES];
static int snap_nv, snap_ne;

static void snapshot_output(void)
{
    snap_nv = vd.n_vertices;
    snap_ne = vd.n_edges + vd.n_border_edges;
    assert_true(snap_nv <= 6 * NSPP_MAX_SITES && snap_ne <= 9 * NSPP_MAX_SITES);
    memcpy(snap_v, vd.vertices, (size_t)snap_nv * sizeof snap_v[0]);
    memcpy(snap_e, vd.edges, (size_t)snap_ne * sizeof snap_e[0]);
}

static void assert_output_as_snapshot(void)
{
    assert_int_equal(vd.n_vertices, snap_nv);
    assert_int_equal(vd.n_edges + vd.n_border_edges, snap_ne);
    assert_memory_equal(vd.vertices, snap_v, (size_t)snap_nv * sizeof snap_v[0]);
    assert_memory_equal(vd.edges, snap_e, (size_t)snap_ne * sizeof snap_e[0]);
}
#endif

/* Many sites on few rows: the event queue cuts each row into parts (bands of part of a
 * row), whose edges fall between events closer than the keys can tell apart. */
static void test_voronoi_dense_rows(void **state)
{
    (void)state;
    static const int32_t heights[] = {2, 5, 16, 40};
    for (int h = 0; h < (int)(sizeof heights / sizeof heights[0]); h += CHECK_ON_TARGET ? 3 : 1) {
        for (int rep = 0; rep < REPS(6, 2); rep++) {
            rng_seed((uint64_t)(900 + 10 * h + rep));
            const int n = SITES_MAX - rep * 37;
            const int32_t w = rep % 2 == 0 ? 880 : 60;
            for (int i = 0; i < n; i++)
                pts[i] = (nspp_point){rng_range(0, w), rng_range(0, heights[h])};
            const nspp_rect b = {0, 0, w, heights[h]};
            build_and_check(pts, n, b);
#if NSPP_VORONOI_CHECKS
            /* The same output, bit for bit, with whole-row bands. */
            snapshot_output();
            nspp_voronoi_test_whole_rows = 1;
            assert_int_equal(nspp_voronoi_build(&vd, pts, n, b), NSPP_OK);
            nspp_voronoi_test_whole_rows = 0;
            assert_output_as_snapshot();
#endif
        }
    }
}

/* The beach line's skip list: a long beach line (sites in a few rows far apart in x)
 * searched from the head for every site (no hints), with every level and with none
 * above the first but the head's (a plain list): the same output as with hints, bit for
 * bit, and the search steps per site logarithmic with levels (the plain list takes
 * about half the beach line per site, which the bounds tell apart). A tower pool of 3
 * (almost every arc stops at level 2) also gives the same output. The knobs exist in
 * the self-checking builds only (test_voronoi_checked, test_voronoi_narrow_checked). */
static void test_voronoi_skip_list(void **state)
{
    (void)state;
#if !NSPP_VORONOI_CHECKS
    skip();
#else
    static const struct {
        int no_hints, max_height, towers;
    } runs[] = {{1, 0, 0}, {1, 1, 0}, {0, 0, 3}};
    rng_seed(77);
    const int n = NSPP_MAX_SITES;
    for (int i = 0; i < n; i++)
        pts[i] = (nspp_point){rng_range(0, 1000), rng_range(0, 3)}; /* spans <= 1023: narrow builds too */
    const nspp_rect b = {0, 0, 1000, 3};
    build_and_check(pts, n, b);
    snapshot_output();
    for (int r = 0; r < 3; r++) {
        nspp_voronoi_test_no_hints = runs[r].no_hints;
        nspp_voronoi_test_max_height = runs[r].max_height;
        nspp_voronoi_test_towers = runs[r].towers;
        nspp_voronoi_test_find_steps = 0;
        const nspp_status st = nspp_voronoi_build(&vd, pts, n, b);
        nspp_voronoi_test_no_hints = nspp_voronoi_test_max_height = nspp_voronoi_test_towers = 0;
        assert_int_equal(st, NSPP_OK);
        assert_output_as_snapshot();
        const double per_site = (double)nspp_voronoi_test_find_steps / n;
        printf("skip list: hints %s, height limit %d, towers %d: %.1f search steps per site\n",
               runs[r].no_hints ? "off" : "on", runs[r].max_height, runs[r].towers, per_site);
        if (r == 0)
            assert_true(per_site < 60.0);
        else if (r == 1)
            assert_true(per_site > 150.0);
    }
#endif
}

static void test_voronoi_clustered(void **state)
{
    (void)state;
    for (int rep = 0; rep < REPS(5, 1); rep++) {
        rng_seed((uint64_t)(500 + rep));
        const int n = CAP(400);
        for (int i = 0; i < n; i++) {
            const int c = i % 5;
            const int32_t cx = 100 + 150 * c, cy = 800 - 140 * c;
            pts[i] = (nspp_point){cx + rng_range(-20, 20), cy + rng_range(-20, 20)};
        }
        build_and_check(pts, n, box880);
    }
}

static void test_voronoi_lattice_30x30_degree4(void **state)
{
    (void)state;
    /* 900 sites > NSPP_MAX_SITES at the default; use 22 x 22 = 484 (14 x 14 = 196 on the
     * target) then check counts. */
    const int k = SITES_MAX >= 900 ? 30 : SITES_MAX >= 484 ? 22 : 14;
    int n = 0;
    for (int i = 0; i < k; i++)
        for (int j = 0; j < k; j++)
            pts[n++] = (nspp_point){20 + 20 * i, 20 + 20 * j};
    const nspp_rect b = {0, 0, 20 * k + 20, 20 * k + 20};
    build_and_check(pts, n, b);
    /* Each lattice square gives ONE degree-4 vertex. */
    assert_int_equal(interior_vertices(&vd), (k - 1) * (k - 1));
    assert_int_equal(vd.n_edges, 2 * k * (k - 1));
}

static void test_voronoi_lattice_variants(void **state)
{
    (void)state;
    /* Rotated/skewed lattices and lattices touching the bounds. */
    int n = 0;
    for (int i = 0; i < 12; i++)
        for (int j = 0; j < 12; j++)
            pts[n++] = (nspp_point){80 * i, 80 * j};
    build_and_check(pts, n, box880);
    n = 0;
    const int r = NSPP_MAX_SITES >= 225 ? 15 : 14;
    for (int i = 0; i < r; i++)
        for (int j = 0; j < r; j++)
            pts[n++] = (nspp_point){300 + 10 * i - 10 * j, 100 + 10 * i + 10 * j};
    build_and_check(pts, n, box880);
    n = 0;
    for (int i = 0; i < 14; i++)
        for (int j = 0; j < 14; j++)
            pts[n++] = (nspp_point){40 + 60 * i + 30 * (j & 1), 40 + 52 * j}; /* near-hexagonal */
    build_and_check(pts, n, box880);
}

static void test_voronoi_collinear_rows(void **state)
{
    (void)state;
    int n = 0;
    for (int i = 0; i < 12; i++)
        pts[n++] = (nspp_point){40 + 70 * i, 300};
    build_and_check(pts, n, box880);
    assert_int_equal(vd.n_edges, n - 1);
    assert_int_equal(interior_vertices(&vd), 0);
    n = 0;
    for (int i = 0; i < CAP(300); i++)
        pts[n++] = (nspp_point){500, 2 * i + 100};
    build_and_check(pts, n, box880);
    assert_int_equal(vd.n_edges, n - 1);
    assert_int_equal(interior_vertices(&vd), 0);
    n = 0;
    for (int i = 0; i < 80; i++)
        pts[n++] = (nspp_point){10 * i + 20, 10 * i + 30};
    build_and_check(pts, n, box880);
    assert_int_equal(vd.n_edges, n - 1);
    assert_int_equal(interior_vertices(&vd), 0);
    n = 0;
    for (int i = 0; i < 80; i++)
        pts[n++] = (nspp_point){860 - 10 * i, 3 * i + 30}; /* anti-diagonal, slope -3/10 */
    build_and_check(pts, n, box880);
    assert_int_equal(vd.n_edges, n - 1);
    /* Two parallel rows. */
    n = 0;
    for (int i = 0; i < 20; i++) {
        pts[n++] = (nspp_point){40 * i + 40, 200};
        pts[n++] = (nspp_point){40 * i + 40, 240};
    }
    build_and_check(pts, n, box880);
}

static void test_voronoi_duplicates(void **state)
{
    (void)state;
    pts[0] = (nspp_point){100, 100};
    pts[1] = (nspp_point){100, 100};
    build_and_check(pts, 2, box880);
    assert_int_equal(vd.n_duplicates, 1);
    assert_int_equal(vd.site_rep[1], 0);
    rng_seed(9);
    const int n = CAP(300);
    for (int i = 0; i < n; i++)
        pts[i] = i < 100 ? (nspp_point){rng_range(0, 880), rng_range(0, 880)} : pts[rng_range(0, 99)];
    build_and_check(pts, n, box880);
    assert_int_equal(vd.n_duplicates >= n - 100, 1);
}

static void test_voronoi_square_corners_one_vertex(void **state)
{
    (void)state;
    const nspp_point sq[4] = {{300, 300}, {500, 300}, {300, 500}, {500, 500}};
    build_and_check(sq, 4, box880);
    assert_int_equal(interior_vertices(&vd), 1);
    assert_int_equal(vd.n_edges, 4);
    /* Square with its centre: 4 degree-3 vertices; square touching the bounds. */
    const nspp_point sq5[5] = {{300, 300}, {500, 300}, {300, 500}, {500, 500}, {400, 400}};
    build_and_check(sq5, 5, box880);
    const nspp_point corners[4] = {{0, 0}, {880, 0}, {0, 880}, {880, 880}};
    build_and_check(corners, 4, box880);
    assert_int_equal(interior_vertices(&vd), 1);
}

static int circle_points(nspp_point *out, int want, int32_t r, int32_t cx, int32_t cy)
{
    /* All integer points on x^2 + y^2 = r^2, sorted by angle, first `want` of them. */
    static nspp_point tmp[4096];
    static double ang[4096];
    int k = 0;
    for (int32_t x = -r; x <= r; x++) {
        const int64_t y2 = (int64_t)r * r - (int64_t)x * x;
        const int32_t y = (int32_t)llround(sqrt((double)y2));
        for (int sgn = -1; sgn <= 1; sgn += 2) {
            if ((int64_t)y * y == y2 && !(y == 0 && sgn > 0) && k < 4096) {
                tmp[k] = (nspp_point){x, sgn * y};
                ang[k] = atan2((double)(sgn * y), (double)x);
                k++;
            }
        }
    }
    for (int i = 1; i < k; i++)
        for (int j = i; j > 0 && ang[j - 1] > ang[j]; j--) {
            const double ta = ang[j];
            ang[j] = ang[j - 1];
            ang[j - 1] = ta;
            const nspp_point tp = tmp[j];
            tmp[j] = tmp[j - 1];
            tmp[j - 1] = tp;
        }
    const int n = k < want ? k : want;
    for (int i = 0; i < n; i++)
        out[i] = (nspp_point){cx + tmp[i * k / n].x, cy + tmp[i * k / n].y};
    return n;
}

static void test_voronoi_cocircular_64(void **state)
{
    (void)state;
    if (!NSPP_VORONOI_INT128) /* spans 2210 px */
        skip();
    /* r = 1105 = 5 * 13 * 17 has 108 integer points; take 64 of them. */
    const int n = circle_points(pts, 64, 1105, 1200, 1200);
    assert_int_equal(n, 64);
    const nspp_rect b = {0, 0, 2400, 2400};
    build_and_check(pts, n, b);
    assert_int_equal(interior_vertices(&vd), 1);
    assert_int_equal(vd.n_edges, 64);
    /* Plus the centre: one cell that is a 64-gon. */
    pts[64] = (nspp_point){1200, 1200};
    build_and_check(pts, 65, b);
#if NSPP_VORONOI_CELLS
    const nspp_vor_index *ce;
    assert_int_equal(nspp_voronoi_cell(&vd, 64, &ce), 64);
#endif
    /* All 108 points and two concentric circles (5^3 = 125 has 16 points). */
    int m = circle_points(pts, 108, 1105, 1200, 1200);
    m += circle_points(pts + m, 16, 125, 1200, 1200);
    build_and_check(pts, m, b);
}

/* Planner-like input: boundary points every 80 px, rectangle obstacles with corners and
 * points every 40 px on their edges (paper §3.1). */
static int paper_sites(nspp_point *out, int cap)
{
    int n = 0;
    for (int t = 0; t < 880; t += 80) {
        if (n + 4 > cap)
            return n;
        out[n++] = (nspp_point){t, 0};
        out[n++] = (nspp_point){880, t};
        out[n++] = (nspp_point){880 - t, 880};
        out[n++] = (nspp_point){0, 880 - t};
    }
    static const nspp_rect obs[] = {{200, 200, 360, 320}, {520, 160, 680, 400}, {120, 520, 400, 600},
                                    {560, 560, 760, 760}, {400, 400, 480, 480}};
    for (int o = 0; o < (int)(sizeof obs / sizeof obs[0]); o++) {
        const nspp_rect r = obs[o];
        for (int x = r.x0; x < r.x1 && n + 2 <= cap; x += 40) {
            out[n++] = (nspp_point){x, r.y0};
            out[n++] = (nspp_point){x + (r.x1 - r.x0) - (x - r.x0), r.y1};
        }
        for (int y = r.y0; y < r.y1 && n + 2 <= cap; y += 40) {
            out[n++] = (nspp_point){r.x1, y};
            out[n++] = (nspp_point){r.x0, y + (r.y1 - r.y0) - (y - r.y0)};
        }
    }
    return n;
}

static void test_voronoi_paper_like_input(void **state)
{
    (void)state;
    int n = paper_sites(pts, NSPP_MAX_SITES - 1);
    build_and_check(pts, n, box880);
    /* Plus the robot's own centre on grid-aligned positions. */
    for (int k = 0; k < REPS(20, 4); k++) {
        pts[n] = (nspp_point){40 * (k + 1), 40 * ((3 * k) % 21 + 1)};
        build_and_check(pts, n + 1, box880);
    }
    /* The same scaled x1000 (the exact range). */
    for (int i = 0; i < n; i++)
        pts[i] = (nspp_point){pts[i].x * 1000, pts[i].y * 1000};
    build_and_check(pts, n, (nspp_rect){0, 0, 880000, 880000});
}

/* The small-span path (span <= 1023) and the wide path give the same diagram: P is built
 * on the small path, 2P on the wide one (span > 1023); scaling by 2 is exact in float, so
 * the whole output must agree byte for byte (positions doubled). Lattices and 9 x 9 boxes
 * make exact event ties, co-circular vertices and collinear rows on both paths. */
static void compare_small_wide(const nspp_point *p, int n, nspp_rect b)
{
    static nspp_point p2[NSPP_MAX_SITES];
    build_and_check(p, n, b);
    memcpy(&vd2, &vd, sizeof vd);
    for (int i = 0; i < n; i++)
        p2[i] = (nspp_point){2 * p[i].x, 2 * p[i].y};
    const nspp_rect b2 = {2 * b.x0, 2 * b.y0, 2 * b.x1, 2 * b.y1};
    build_and_check(p2, n, b2);
    assert_int_equal(vd.n_vertices, vd2.n_vertices);
    assert_int_equal(vd.n_edges, vd2.n_edges);
    assert_int_equal(vd.n_border_edges, vd2.n_border_edges);
    for (int v = 0; v < vd.n_vertices; v++) {
        assert_true(vd.vertices[v].x == 2.0f * vd2.vertices[v].x && vd.vertices[v].y == 2.0f * vd2.vertices[v].y);
        assert_int_equal(vd.vertex_flags[v], vd2.vertex_flags[v]);
    }
    assert_memory_equal(vd.edges, vd2.edges, sizeof vd.edges[0] * (size_t)(vd.n_edges + vd.n_border_edges));
    assert_memory_equal(vd.site_rep, vd2.site_rep, sizeof vd.site_rep[0] * (size_t)n);
#if NSPP_VORONOI_CELLS
    assert_memory_equal(vd.cell_start, vd2.cell_start, sizeof vd.cell_start[0] * (size_t)(n + 1));
    assert_memory_equal(NSPP_VORONOI_CELL_EDGES(&vd), NSPP_VORONOI_CELL_EDGES(&vd2),
                        sizeof(nspp_vor_index) * (size_t)vd.cell_start[n]);
#endif
}

static void test_voronoi_small_span_matches_wide(void **state)
{
    (void)state;
    if (!NSPP_VORONOI_INT128)
        skip();
    rng_seed(1023);
    for (int it = 0; it < REPS(60, 12); it++) {
        const int kind = it % 4, n = 3 + (int)(rng_next() % 200);
        const int32_t box = kind == 0 ? 1023 : (kind == 1 ? 8 : 880);
        for (int i = 0; i < n; i++) {
            if (kind == 3)
                pts[i] = (nspp_point){40 * rng_range(0, 22), 40 * rng_range(0, 22)};
            else
                pts[i] = (nspp_point){rng_range(0, box), rng_range(0, box)};
        }
        if (kind == 0) { /* exactly the largest small span */
            pts[0] = (nspp_point){0, 0};
            pts[1] = (nspp_point){1023, 1023};
        }
        const nspp_rect b = {0, 0, kind == 3 ? 880 : box, kind == 3 ? 880 : box};
        compare_small_wide(pts, n, b);
    }
    const int n = paper_sites(pts, NSPP_MAX_SITES);
    compare_small_wide(pts, n, box880);
}

static void test_voronoi_range_limits(void **state)
{
    (void)state;
    const int32_t M = NSPP_VORONOI_SPAN_MAX;
    const nspp_rect b = {0, 0, M, M};
    pts[0] = (nspp_point){0, 0};
    pts[1] = (nspp_point){M, 0};
    pts[2] = (nspp_point){0, M};
    pts[3] = (nspp_point){M, M};
    pts[4] = (nspp_point){1, M - 1};
    pts[5] = (nspp_point){M - 1, 1};
    pts[6] = (nspp_point){M / 2, M / 2 + 1};
    build_and_check(pts, 7, b);
    /* Nearly collinear triples at full span: huge circles. */
    pts[0] = (nspp_point){0, 0};
    pts[1] = (nspp_point){M / 2, 1};
    pts[2] = (nspp_point){M, 0};
    pts[3] = (nspp_point){M / 2, M};
    pts[4] = (nspp_point){M / 3, M - 1};
    build_and_check(pts, 5, b);
    for (int rep = 0; rep < REPS(4, 1); rep++) {
        rng_seed((uint64_t)(4242 + rep));
        for (int i = 0; i < CAP(300); i++)
            pts[i] = (nspp_point){rng_range(0, M), rng_range(0, M)};
        build_and_check(pts, CAP(300), b);
    }
    /* Translated to the coordinate limit. */
    const int32_t L = NSPP_VORONOI_COORD_LIMIT;
    const nspp_rect bt = {L - M, -L, L, -L + M};
    for (int i = 0; i < CAP(200); i++)
        pts[i] = (nspp_point){rng_range(L - M, L), rng_range(-L, -L + M)};
    build_and_check(pts, CAP(200), bt);
    /* Beyond the range. */
    pts[0] = (nspp_point){0, 0};
    pts[1] = (nspp_point){M + 1, 5};
    assert_int_equal(nspp_voronoi_build(&vd, pts, 2, (nspp_rect){0, 0, M + 1, M + 1}), NSPP_ERR_RANGE);
    pts[1] = (nspp_point){5, L + 1};
    assert_int_equal(nspp_voronoi_build(&vd, pts, 2, (nspp_rect){0, 0, 10, INT32_MAX}), NSPP_ERR_RANGE);
}

/* A Voronoi vertex exactly on a side of the bounds: three sites on a circle (radius 5k)
 * whose centre lies on that side, all inside the box; the edge that leaves the centre
 * outwards only touches the box. Its floats are far from exact at these sizes (the centre
 * is computed from a site 3k..5k px away), but the vertex must be one point on the side,
 * not a vertex and a border point beside it (before the exact side test, 114 of these 606
 * boxes on the left side gave two). */
static void test_voronoi_vertex_exactly_on_the_bounds(void **state)
{
    (void)state;
    int runs = 0;
    for (int32_t k = 1; k < 100000; k += 997) {
        if (10 * (int64_t)k > NSPP_VORONOI_SPAN_LIMIT)
            break; /* narrow builds: small boxes only */
        for (int32_t off = 0; off < 15000000; off += 2999993)
            for (int side = 0; side < 4; side++) {
                /* Local (u, v): u >= 0 into the box from the side, v along it; the centre
                 * is (0, 0) and the sites (3k, 4k), (5k, 0), (3k, -4k). */
                const int32_t u[3] = {3 * k, 5 * k, 3 * k}, v[3] = {4 * k, 0, -4 * k};
                for (int i = 0; i < 3; i++) {
                    const int32_t uu = side & 1 ? -u[i] : u[i];
                    pts[i] = side < 2 ? (nspp_point){off + uu, v[i]} : (nspp_point){v[i], off + uu};
                }
                const int32_t lo = side & 1 ? off - 10 * k : off, hi = side & 1 ? off : off + 10 * k;
                const nspp_rect b = side < 2 ? (nspp_rect){lo, -5 * k, hi, 5 * k} : (nspp_rect){-5 * k, lo, 5 * k, hi};
                build_and_check(pts, 3, b);
                const float cx = side < 2 ? (float)off : 0.0f, cy = side < 2 ? 0.0f : (float)off;
                int at_centre = 0;
                for (int i = 0; i < vd.n_vertices; i++) {
                    const double dx = (double)vd.vertices[i].x - cx, dy = (double)vd.vertices[i].y - cy;
                    if (dx * dx + dy * dy < 1e-6 * (double)k * k) /* within k / 1000 px */
                        at_centre++;
                }
                if (at_centre != 1)
                    fail_msg("k %d off %d side %d: %d vertices at the centre", k, off, side, at_centre);
                runs++;
            }
    }
    assert_true(runs >= 16);
}

static void test_voronoi_invalid_input(void **state)
{
    (void)state;
    pts[0] = (nspp_point){10, 10};
    pts[1] = (nspp_point){900, 10};
    assert_int_equal(nspp_voronoi_build(&vd, pts, 2, box880), NSPP_ERR_INVALID);
    assert_int_equal(nspp_voronoi_build(&vd, pts, -1, box880), NSPP_ERR_INVALID);
    assert_int_equal(nspp_voronoi_build(&vd, pts, 1, (nspp_rect){0, 0, 0, 10}), NSPP_ERR_INVALID);
    expect_assert_failure(nspp_voronoi_build(NULL, pts, 1, box880));
}

static void test_voronoi_capacity_exact_and_over(void **state)
{
    (void)state;
    rng_seed(31337);
    for (int i = 0; i < NSPP_MAX_SITES + 1; i++)
        pts[i] = (nspp_point){rng_range(0, 880), rng_range(0, 880)};
    build_and_check(pts, NSPP_MAX_SITES, box880);
    assert_int_equal(nspp_voronoi_build(&vd, pts, NSPP_MAX_SITES + 1, box880), NSPP_ERR_CAPACITY);
    /* Worst cases for the beach line (2n - 1 arcs) and for cell sizes. */
    for (int i = 0; i < NSPP_MAX_SITES; i++)
        pts[i] = (nspp_point){440, i};
    build_and_check(pts, NSPP_MAX_SITES, box880);
    for (int i = 0; i < NSPP_MAX_SITES; i++)
        pts[i] = (nspp_point){(i * 37) % 881, i % 2 ? 0 : 880};
    build_and_check(pts, NSPP_MAX_SITES, box880);
    const int k = circle_points(pts, NSPP_MAX_SITES - 1, 5 * 13 * 17 * 29, 40000, 40000);
    pts[k] = (nspp_point){40000, 40000};
    build_and_check(pts, k + 1, (nspp_rect){0, 0, 80000, 80000});
}

static void test_voronoi_deterministic(void **state)
{
    (void)state;
    rng_seed(5);
    const int n = CAP(400);
    for (int i = 0; i < n; i++)
        pts[i] = (nspp_point){rng_range(0, 40) * 20, rng_range(0, 40) * 20};
    assert_int_equal(nspp_voronoi_build(&vd, pts, n, box880), NSPP_OK);
    memset(&vd2, 0xA5, sizeof vd2);
    assert_int_equal(nspp_voronoi_build(&vd2, pts, n, box880), NSPP_OK);
    assert_int_equal(vd.n_vertices, vd2.n_vertices);
    assert_int_equal(vd.n_edges, vd2.n_edges);
    assert_memory_equal(vd.vertices, vd2.vertices, sizeof(nspp_vec) * (size_t)vd.n_vertices);
    assert_memory_equal(vd.edges, vd2.edges, sizeof(nspp_voronoi_edge) * (size_t)(vd.n_edges + vd.n_border_edges));
#if NSPP_VORONOI_CELLS
    assert_memory_equal(vd.cell_start, vd2.cell_start, sizeof(nspp_vor_index) * (size_t)(n + 1));
#endif
    assert_int_equal(oracle(&vd, pts, n, box880), 0);
}

static void test_voronoi_big_uniform(void **state)
{
    (void)state;
    /* Up to 2000 sites when the build allows it (NSPP_MAX_SITES), else the capacity. */
    const int n = CAP(2000);
    rng_seed(2000);
    for (int i = 0; i < n; i++)
        pts[i] = (nspp_point){rng_range(0, 880000), rng_range(0, 880000)};
    build_and_check(pts, n, (nspp_rect){0, 0, 880000, 880000});
}

static void test_voronoi_regress_event_order(void **state)
{
    (void)state;
    build_and_check(voronoi_regress_event_order, 5, (nspp_rect){0, 0, 8, 8});
}

static void test_voronoi_regress_far_clip(void **state)
{
    (void)state;
    const int n = (int)(sizeof voronoi_regress_far_clip / sizeof voronoi_regress_far_clip[0]);
    build_and_check(voronoi_regress_far_clip, n, (nspp_rect){0, 0, NSPP_VORONOI_SPAN_MAX, NSPP_VORONOI_SPAN_MAX});
}

/* Topology does not depend on where the box lies: the build of p + (off, off) in
 * b + (off, off) has the same edges, flags and cells as the build of p in b (which gets
 * the full oracle), and its vertices are the translated ones up to float rounding. */
static void check_translated(const nspp_point *p, int n, nspp_rect b, int32_t off)
{
    build_and_check(p, n, b);
    nspp_point q[16];
    assert_true(n <= 16);
    for (int i = 0; i < n; i++)
        q[i] = (nspp_point){p[i].x + off, p[i].y + off};
    const nspp_rect bt = {b.x0 + off, b.y0 + off, b.x1 + off, b.y1 + off};
    assert_int_equal(nspp_voronoi_build(&vd2, q, n, bt), NSPP_OK);
    assert_int_equal(vd2.n_vertices, vd.n_vertices);
    assert_int_equal(vd2.n_edges, vd.n_edges);
    assert_int_equal(vd2.n_border_edges, vd.n_border_edges);
    const int ne = vd.n_edges + vd.n_border_edges;
    assert_memory_equal(vd2.edges, vd.edges, (size_t)ne * sizeof vd.edges[0]);
    assert_memory_equal(vd2.vertex_flags, vd.vertex_flags, (size_t)vd.n_vertices);
#if NSPP_VORONOI_CELLS
    assert_memory_equal(vd2.cell_start, vd.cell_start, (size_t)(n + 1) * sizeof vd.cell_start[0]);
    assert_memory_equal(NSPP_VORONOI_CELL_EDGES(&vd2), NSPP_VORONOI_CELL_EDGES(&vd),
                        (size_t)vd.cell_start[n] * sizeof(nspp_vor_index));
#endif
    const double ulp = ldexp(1.0, (int)ceil(log2(fabs((double)off) + 2.0 * (b.x1 - b.x0) + 1.0)) - 23);
    for (int v = 0; v < vd.n_vertices; v++) {
        assert_true(fabs((double)vd2.vertices[v].x - ((double)vd.vertices[v].x + off)) <= 2.0 * ulp);
        assert_true(fabs((double)vd2.vertices[v].y - ((double)vd.vertices[v].y + off)) <= 2.0 * ulp);
    }
}

static void test_voronoi_regress_border_tie(void **state)
{
    (void)state;
    check_translated(voronoi_regress_border_tie, 4, (nspp_rect){0, 0, VORONOI_REGRESS_BORDER_TIE_BOX,
                     VORONOI_REGRESS_BORDER_TIE_BOX}, VORONOI_REGRESS_BORDER_TIE_OFFSET);
}

static void test_voronoi_regress_top_range_clip(void **state)
{
    (void)state;
    check_translated(voronoi_regress_top_range_clip, 3, (nspp_rect){0, 0, VORONOI_REGRESS_TOP_RANGE_BOX,
                     VORONOI_REGRESS_TOP_RANGE_BOX}, VORONOI_REGRESS_TOP_RANGE_OFFSET);
    /* Also with the oracle at the top of the range (float positions 1 px apart). */
    nspp_point q[3];
    for (int i = 0; i < 3; i++)
        q[i] = (nspp_point){voronoi_regress_top_range_clip[i].x + VORONOI_REGRESS_TOP_RANGE_OFFSET,
                            voronoi_regress_top_range_clip[i].y + VORONOI_REGRESS_TOP_RANGE_OFFSET};
    const int32_t o = VORONOI_REGRESS_TOP_RANGE_OFFSET, w = VORONOI_REGRESS_TOP_RANGE_BOX;
    build_and_check(q, 3, (nspp_rect){o, o, o + w, o + w});
    /* The fuzz input's own place, 2^30 - 65, is beyond the range now. */
    const int32_t old = VORONOI_REGRESS_TOP_RANGE_OLD_OFFSET;
    for (int i = 0; i < 3; i++)
        q[i] = (nspp_point){voronoi_regress_top_range_clip[i].x + old, voronoi_regress_top_range_clip[i].y + old};
    assert_int_equal(nspp_voronoi_build(&vd, q, 3, (nspp_rect){old, old, old + w, old + w}), NSPP_ERR_RANGE);
    assert_int_equal(nspp_voronoi_build(&vd, voronoi_regress_top_range_clip, 3, (nspp_rect){0, 0, w, old + w}),
                     NSPP_ERR_RANGE);
}

/* NSPP_VORONOI_INT128 0 (the firmware, without the wide arithmetic): sites spanning up to
 * 1023 px build and pass the oracle, one px more in x or y is NSPP_ERR_RANGE. */
static void test_voronoi_narrow_build_span_limit(void **state)
{
    (void)state;
    if (NSPP_VORONOI_INT128)
        skip();
    assert_int_equal(NSPP_VORONOI_SPAN_LIMIT, 1023);
    const nspp_rect b = {-5, -5, 1030, 1030};
    rng_seed(77);
    for (int i = 0; i < 200; i++)
        pts[i] = (nspp_point){rng_range(0, 1023), rng_range(0, 1023)};
    pts[0] = (nspp_point){0, 0};
    pts[1] = (nspp_point){1023, 1023};
    build_and_check(pts, 200, b);
    for (int k = 0; k < 2; k++) {
        pts[1] = k ? (nspp_point){1023, 1024} : (nspp_point){1024, 1023};
        assert_int_equal(nspp_voronoi_build(&vd, pts, 200, b), NSPP_ERR_RANGE);
    }
    /* Far from the origin too (the limit is on the span). */
    const int32_t o = NSPP_VORONOI_COORD_LIMIT - 1030;
    for (int i = 0; i < 200; i++)
        pts[i] = (nspp_point){rng_range(o, o + 1023), rng_range(o, o + 1023)};
    pts[0] = (nspp_point){o, o};
    build_and_check(pts, 200, (nspp_rect){o, o, o + 1030, o + 1030});
    pts[1] = (nspp_point){o + 1024, o};
    assert_int_equal(nspp_voronoi_build(&vd, pts, 200, (nspp_rect){o, o, o + 1030, o + 1030}), NSPP_ERR_RANGE);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_voronoi_small_cases),
        cmocka_unit_test(test_voronoi_uniform_random),
        cmocka_unit_test(test_voronoi_small_box_many_ties),
        cmocka_unit_test(test_voronoi_dense_rows),
        cmocka_unit_test(test_voronoi_skip_list),
        cmocka_unit_test(test_voronoi_clustered),
        cmocka_unit_test(test_voronoi_lattice_30x30_degree4),
        cmocka_unit_test(test_voronoi_lattice_variants),
        cmocka_unit_test(test_voronoi_collinear_rows),
        cmocka_unit_test(test_voronoi_duplicates),
        cmocka_unit_test(test_voronoi_square_corners_one_vertex),
        cmocka_unit_test(test_voronoi_cocircular_64),
        cmocka_unit_test(test_voronoi_paper_like_input),
        cmocka_unit_test(test_voronoi_small_span_matches_wide),
        cmocka_unit_test(test_voronoi_range_limits),
        cmocka_unit_test(test_voronoi_vertex_exactly_on_the_bounds),
        cmocka_unit_test(test_voronoi_invalid_input),
        cmocka_unit_test(test_voronoi_capacity_exact_and_over),
        cmocka_unit_test(test_voronoi_deterministic),
        cmocka_unit_test(test_voronoi_big_uniform),
        cmocka_unit_test(test_voronoi_regress_event_order),
        cmocka_unit_test(test_voronoi_regress_far_clip),
        cmocka_unit_test(test_voronoi_regress_border_tie),
        cmocka_unit_test(test_voronoi_regress_top_range_clip),
        cmocka_unit_test(test_voronoi_narrow_build_span_limit),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
