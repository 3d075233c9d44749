/* Kept until tests/test_voronoi.c runs on the target (firmware/fw.mk). Cortex-M4F port of the core Voronoi tests: the brute-force oracle (every edge point
 * equidistant to its two sites and no site closer; cells tile the bounds; each cell
 * holds its site) on small lattice, collinear, duplicate and random inputs, plus the
 * capacity and input statuses. The 44 KiB workspace (default capacity) is static. */
#include <math.h>

#include <nspp/geom.h>
#include <nspp/voronoi.h>

#include "fw_test.h"

static nspp_voronoi vd;
static nspp_point sites[NSPP_MAX_SITES + 1];

static const nspp_rect box = {0, 0, 200, 160};

static float dist(nspp_vec p, nspp_point s)
{
    const float dx = p.x - (float)s.x, dy = p.y - (float)s.y;
    return sqrtf(dx * dx + dy * dy);
}

/* p lies on the bisector of sites a and b and no site is closer (tolerance eps px). */
static void check_on_edge(nspp_vec p, int a, int b, int n, float eps)
{
    const float da = dist(p, sites[a]), db = dist(p, sites[b]);
    FW_CHECK_NEAR(da, db, eps);
    for (int k = 0; k < n; k++)
        FW_CHECK(dist(p, sites[k]) >= da - eps);
}

/* Full oracle after a successful build of sites[0 .. n-1]; returns the number of
 * interior (non-border) vertices. */
static int check_diagram(int n)
{
    const float eps = 1e-2f;
    FW_CHECK_EQ(vd.n_sites, n);
    FW_CHECK(vd.n_vertices <= NSPP_VORONOI_MAX_VERTICES);
    FW_CHECK(vd.n_edges + vd.n_border_edges <= NSPP_VORONOI_MAX_EDGES);
    int interior = 0;
    for (int v = 0; v < vd.n_vertices; v++) {
        nspp_vec p = vd.vertices[v];
        FW_CHECK(p.x >= (float)box.x0 - eps && p.x <= (float)box.x1 + eps);
        FW_CHECK(p.y >= (float)box.y0 - eps && p.y <= (float)box.y1 + eps);
        interior += (vd.vertex_flags[v] & NSPP_VORONOI_VERTEX_BORDER) == 0;
        /* Co-circular sites give one vertex, never two coincident ones. */
        for (int w = 0; w < v; w++) {
            const float dx = p.x - vd.vertices[w].x, dy = p.y - vd.vertices[w].y;
            FW_CHECK(dx * dx + dy * dy > 1e-4f);
        }
    }
    for (int e = 0; e < vd.n_edges; e++) {
        const nspp_voronoi_edge *ed = &vd.edges[e];
        FW_CHECK(ed->site[0] >= 0 && ed->site[0] < n && ed->site[1] >= 0 && ed->site[1] < n);
        FW_CHECK(ed->vertex[0] >= 0 && ed->vertex[0] < vd.n_vertices);
        FW_CHECK(ed->vertex[1] >= 0 && ed->vertex[1] < vd.n_vertices);
        nspp_vec a = vd.vertices[ed->vertex[0]], b = vd.vertices[ed->vertex[1]];
        nspp_vec m = {0.5f * (a.x + b.x), 0.5f * (a.y + b.y)};
        check_on_edge(a, ed->site[0], ed->site[1], n, eps);
        check_on_edge(b, ed->site[0], ed->site[1], n, eps);
        check_on_edge(m, ed->site[0], ed->site[1], n, eps);
    }
#if NSPP_VORONOI_CELLS
    /* Cells: closed polygons (consecutive edges share a vertex) that hold their site and
     * tile the bounds (areas add up). */
    float area = 0.0f;
    int dups = 0;
    for (int i = 0; i < n; i++) {
        const nspp_vor_index *ce;
        const int k = nspp_voronoi_cell(&vd, i, &ce);
        if (vd.site_rep[i] != i) {
            FW_CHECK_EQ(k, 0);
            FW_CHECK(sites[vd.site_rep[i]].x == sites[i].x && sites[vd.site_rep[i]].y == sites[i].y);
            dups++;
            continue;
        }
        FW_CHECK(k >= 3 || (k >= 2 && n <= 2));
        float a2 = 0.0f;
        nspp_vec first = {0, 0}, prev = {0, 0};
        for (int j = 0; j < k; j++) {
            const nspp_voronoi_edge *e0 = &vd.edges[ce[j]], *e1 = &vd.edges[ce[(j + 1) % k]];
            int shared = -1;
            for (int s = 0; s < 2; s++)
                for (int t = 0; t < 2; t++)
                    if (e0->vertex[s] == e1->vertex[t])
                        shared = e0->vertex[s];
            FW_CHECK(shared >= 0);
            nspp_vec p = vd.vertices[shared];
            if (j == 0)
                first = p;
            else
                a2 += prev.x * p.y - p.x * prev.y;
            prev = p;
        }
        a2 += prev.x * first.y - first.x * prev.y;
        FW_CHECK(a2 > 0.0f); /* counter-clockwise in a y-up frame */
        area += 0.5f * a2;
    }
    FW_CHECK_EQ(vd.n_duplicates, dups);
    const float want = (float)(box.x1 - box.x0) * (float)(box.y1 - box.y0);
    FW_CHECK_NEAR(area, want, want * 1e-4f);
#else
    /* No cells (NSPP_VORONOI_CELLS 0): no border edges and no corner vertices, every
     * vertex on the bounds is a clipped end of a Voronoi edge (or a vertex there), and
     * duplicates are still named and counted. */
    FW_CHECK_EQ(vd.n_border_edges, 0);
    for (int v = 0; v < vd.n_vertices; v++) {
        FW_CHECK((vd.vertex_flags[v] & NSPP_VORONOI_VERTEX_CORNER) == 0);
        int used = 0;
        for (int e = 0; e < vd.n_edges; e++)
            used |= vd.edges[e].vertex[0] == v || vd.edges[e].vertex[1] == v;
        FW_CHECK(used);
    }
    int dups = 0;
    for (int i = 0; i < n; i++)
        if (vd.site_rep[i] != i) {
            FW_CHECK(sites[vd.site_rep[i]].x == sites[i].x && sites[vd.site_rep[i]].y == sites[i].y);
            dups++;
        }
    FW_CHECK_EQ(vd.n_duplicates, dups);
#endif
    return interior;
}

static void test_voronoi_random_oracle(void **state)
{
    (void)state;
    fw_rng r = {2021u};
    for (int round = 0; round < 4; round++) {
        const int n = 10 + 12 * round;
        for (int i = 0; i < n; i++)
            sites[i] = (nspp_point){fw_rand_range(&r, 1, 199), fw_rand_range(&r, 1, 159)};
        FW_CHECK_STATUS(nspp_voronoi_build(&vd, sites, n, box), NSPP_OK);
        const int inner = check_diagram(n);
        /* Euler: at most 2n - 5 interior vertices and 3n - 6 edges. */
        FW_CHECK(inner <= 2 * n - 5);
        FW_CHECK(vd.n_edges <= 3 * n - 6);
    }
}

static void test_voronoi_lattice_cocircular(void **state)
{
    (void)state;
    /* 5 x 4 lattice, 40 px pitch: every interior vertex is a degree-4 vertex. */
    int n = 0;
    for (int y = 0; y < 4; y++)
        for (int x = 0; x < 5; x++)
            sites[n++] = (nspp_point){20 + 40 * x, 20 + 40 * y};
    FW_CHECK_STATUS(nspp_voronoi_build(&vd, sites, n, box), NSPP_OK);
    FW_CHECK_EQ(check_diagram(n), 4 * 3);
    /* Edges: 4 per row between columns (4 rows) + 5 per column pair of rows (3) = 31. */
    FW_CHECK_EQ(vd.n_edges, 4 * 4 + 5 * 3);
}

static void test_voronoi_collinear(void **state)
{
    (void)state;
    const int n = 7;
    for (int i = 0; i < n; i++)
        sites[i] = (nspp_point){10 + 30 * i, 10 + 20 * i};
    FW_CHECK_STATUS(nspp_voronoi_build(&vd, sites, n, box), NSPP_OK);
    FW_CHECK_EQ(check_diagram(n), 0);
    FW_CHECK_EQ(vd.n_edges, n - 1);
    for (int i = 0; i < 5; i++)
        sites[i] = (nspp_point){100, 10 + 30 * i}; /* vertical line */
    FW_CHECK_STATUS(nspp_voronoi_build(&vd, sites, 5, box), NSPP_OK);
    FW_CHECK_EQ(check_diagram(5), 0);
    FW_CHECK_EQ(vd.n_edges, 4);
}

static void test_voronoi_duplicates_and_tiny(void **state)
{
    (void)state;
    sites[0] = (nspp_point){50, 50};
    sites[1] = (nspp_point){150, 80};
    sites[2] = (nspp_point){50, 50};
    sites[3] = (nspp_point){90, 140};
    sites[4] = (nspp_point){150, 80};
    FW_CHECK_STATUS(nspp_voronoi_build(&vd, sites, 5, box), NSPP_OK);
    check_diagram(5);
    FW_CHECK_EQ(vd.n_duplicates, 2);
    FW_CHECK_EQ(vd.site_rep[2], 0);
    FW_CHECK_EQ(vd.site_rep[4], 1);
    FW_CHECK_STATUS(nspp_voronoi_build(&vd, sites, 1, box), NSPP_OK);
    check_diagram(1);
    FW_CHECK_EQ(vd.n_edges, 0);
    FW_CHECK_STATUS(nspp_voronoi_build(&vd, sites, 2, box), NSPP_OK);
    check_diagram(2);
    FW_CHECK_EQ(vd.n_edges, 1);
}

static void test_voronoi_statuses_and_capacity(void **state)
{
    (void)state;
    nspp_rect empty = {0, 0, 0, 10};
    sites[0] = (nspp_point){10, 10};
    sites[1] = (nspp_point){300, 10}; /* outside box */
    FW_CHECK_STATUS(nspp_voronoi_build(&vd, sites, 2, box), NSPP_ERR_INVALID);
    FW_CHECK_STATUS(nspp_voronoi_build(&vd, sites, -1, box), NSPP_ERR_INVALID);
    FW_CHECK_STATUS(nspp_voronoi_build(&vd, sites, 1, empty), NSPP_ERR_INVALID);
    /* Exactly the capacity builds; one more site is refused. */
    fw_rng r = {99u};
    for (int i = 0; i <= NSPP_MAX_SITES; i++)
        sites[i] = (nspp_point){fw_rand_range(&r, 0, 200), fw_rand_range(&r, 0, 160)};
    FW_CHECK_STATUS(nspp_voronoi_build(&vd, sites, NSPP_MAX_SITES + 1, box), NSPP_ERR_CAPACITY);
    FW_CHECK_STATUS(nspp_voronoi_build(&vd, sites, NSPP_MAX_SITES, box), NSPP_OK);
    FW_CHECK_EQ(vd.n_sites, NSPP_MAX_SITES);
}

/* The span limit of this build (NSPP_VORONOI_SPAN_LIMIT: 1023 px without the wide
 * arithmetic, as in the firmware config; 2^20 - 1 with it): a site set spanning exactly
 * the limit builds, one px more is NSPP_ERR_RANGE (x, then y). This file is built twice:
 * fwt_voronoi.elf (config.h defaults) and fwt_voronoi_fwcfg.elf (nspp_fw_config.h). */
static void test_voronoi_span_limit(void **state)
{
    (void)state;
    const int32_t L = NSPP_VORONOI_SPAN_LIMIT;
    const nspp_rect wide = {-10, -10, L + 11, L + 11};
    sites[0] = (nspp_point){0, 0};
    sites[1] = (nspp_point){L, L / 2};
    sites[2] = (nspp_point){L / 3, L};
    FW_CHECK_STATUS(nspp_voronoi_build(&vd, sites, 3, wide), NSPP_OK);
    FW_CHECK_EQ(vd.n_sites, 3);
    sites[1].x = L + 1;
    FW_CHECK_STATUS(nspp_voronoi_build(&vd, sites, 3, wide), NSPP_ERR_RANGE);
    sites[1].x = L;
    sites[2].y = L + 1;
    FW_CHECK_STATUS(nspp_voronoi_build(&vd, sites, 3, wide), NSPP_ERR_RANGE);
#if !NSPP_VORONOI_INT128
    /* The firmware's maps (880 px) stay inside the narrow limit. */
    FW_CHECK(L == 1023);
#endif
}

int main(void)
{
    static const fw_test tests[] = {
        FW_TEST(test_voronoi_random_oracle),
        FW_TEST(test_voronoi_lattice_cocircular),
        FW_TEST(test_voronoi_collinear),
        FW_TEST(test_voronoi_duplicates_and_tiny),
        FW_TEST(test_voronoi_statuses_and_capacity),
        FW_TEST(test_voronoi_span_limit),
    };
    return fw_run("voronoi", tests, FW_COUNT(tests));
}
