#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>
#include <math.h>
#include <string.h>

#include <nspp/graph.h>

static nspp_graph g; /* large: keep off the stack */

static uint32_t rng = 12345u;
static uint32_t next_rand(void)
{
    rng = rng * 1664525u + 1013904223u;
    return rng >> 8;
}

static nspp_point P(int x, int y)
{
    nspp_point p = {x, y};
    return p;
}

static double seg_len(nspp_point a, nspp_point b)
{
    return hypot((double)(a.x - b.x), (double)(a.y - b.y));
}

/* Oracle: Bellman-Ford in double over the link list. */
static void bellman_ford(const nspp_graph *gr, int src, double *d)
{
    for (int u = 0; u < gr->n_nodes; u++)
        d[u] = INFINITY;
    d[src] = 0;
    for (int it = 0; it < gr->n_nodes; it++) {
        int changed = 0;
        for (int e = 0; e < gr->n_links; e++) {
            int a = gr->link[e][0], b = gr->link[e][1];
            double w = seg_len(gr->pt[a], gr->pt[b]);
            if (d[a] + w < d[b]) { d[b] = d[a] + w; changed = 1; }
            if (d[b] + w < d[a]) { d[a] = d[b] + w; changed = 1; }
        }
        if (!changed)
            break;
    }
}

static int has_link(const nspp_graph *gr, int a, int b)
{
    for (int e = 0; e < gr->n_links; e++)
        if (((int)gr->link[e][0] == a && (int)gr->link[e][1] == b) || ((int)gr->link[e][0] == b && (int)gr->link[e][1] == a))
            return 1;
    return 0;
}

static void test_graph_matches_bellman_ford_on_random_graphs(void **state)
{
    (void)state;
    static nspp_graph_index route[NSPP_GRAPH_MAX_NODES];
    static double d[NSPP_GRAPH_MAX_NODES];
    for (int trial = 0; trial < 40; trial++) {
        nspp_graph_reset(&g);
        const int n = 20 + (int)(next_rand() % 200);
        for (int i = 0; i < n; i++)
            assert_int_equal(nspp_graph_add_node(&g, P((int)(next_rand() % 1000), (int)(next_rand() % 1000))), NSPP_OK);
        const int m = n + (int)(next_rand() % (unsigned)(2 * n));
        for (int e = 0; e < m && e < NSPP_GRAPH_MAX_LINKS; e++)
            assert_int_equal(nspp_graph_add_link(&g, (int)(next_rand() % (unsigned)n), (int)(next_rand() % (unsigned)n)), NSPP_OK);
        const int src = (int)(next_rand() % (unsigned)n);
        bellman_ford(&g, src, d);
        for (int dst = 0; dst < n; dst++) {
            int nr = -1;
            float len = -1.0f;
            nspp_status s = nspp_graph_shortest_path(&g, src, dst, route, NSPP_GRAPH_MAX_NODES, &nr, &len);
            if (isinf(d[dst])) {
                assert_int_equal(s, NSPP_ERR_NO_PATH);
                assert_int_equal(nr, 0);
                continue;
            }
            assert_int_equal(s, NSPP_OK);
            assert_true(nr >= 1);
            assert_int_equal(route[0], src);
            assert_int_equal(route[nr - 1], dst);
            double walked = 0;
            for (int i = 0; i + 1 < nr; i++) {
                assert_true(has_link(&g, route[i], route[i + 1]));
                walked += seg_len(g.pt[route[i]], g.pt[route[i + 1]]);
            }
            assert_true(fabs(walked - d[dst]) <= 1e-3 * (1.0 + d[dst]));
            assert_true(fabs((double)len - d[dst]) <= 1e-3 * (1.0 + d[dst]));
        }
    }
}

static void test_graph_equal_cost_routes_break_by_lower_id(void **state)
{
    (void)state;
    nspp_graph_index route[8];
    int nr = 0;
    /* Diamond: 0 -> {1, 2} -> 3, both routes exactly 2 * 50. */
    for (int order = 0; order < 2; order++) {
        nspp_graph_reset(&g);
        nspp_graph_add_node(&g, P(0, 0));
        nspp_graph_add_node(&g, P(30, 40));
        nspp_graph_add_node(&g, P(30, -40));
        nspp_graph_add_node(&g, P(60, 0));
        if (order == 0) {
            nspp_graph_add_link(&g, 0, 1); nspp_graph_add_link(&g, 1, 3);
            nspp_graph_add_link(&g, 0, 2); nspp_graph_add_link(&g, 2, 3);
        } else {
            nspp_graph_add_link(&g, 2, 3); nspp_graph_add_link(&g, 0, 2);
            nspp_graph_add_link(&g, 3, 1); nspp_graph_add_link(&g, 1, 0);
        }
        for (int rep = 0; rep < 3; rep++) {
            assert_int_equal(nspp_graph_shortest_path(&g, 0, 3, route, 8, &nr, NULL), NSPP_OK);
            assert_int_equal(nr, 3);
            assert_int_equal(route[1], 1);
        }
    }
}

static void test_graph_unreachable_is_no_path(void **state)
{
    (void)state;
    nspp_graph_index route[8];
    int nr = 7;
    nspp_graph_reset(&g);
    nspp_graph_add_node(&g, P(0, 0));
    nspp_graph_add_node(&g, P(10, 0));
    nspp_graph_add_node(&g, P(20, 0));
    nspp_graph_add_link(&g, 0, 1);
    assert_int_equal(nspp_graph_shortest_path(&g, 0, 2, route, 8, &nr, NULL), NSPP_ERR_NO_PATH);
    assert_int_equal(nr, 0);
    assert_int_equal(nspp_graph_shortest_path(&g, 0, 0, route, 8, &nr, NULL), NSPP_OK);
    assert_int_equal(nr, 1);
}

static void test_graph_bad_ids_are_invalid(void **state)
{
    (void)state;
    nspp_graph_index route[8];
    nspp_graph_reset(&g);
    nspp_graph_add_node(&g, P(0, 0));
    assert_int_equal(nspp_graph_add_link(&g, 0, 1), NSPP_ERR_INVALID);
    assert_int_equal(nspp_graph_add_link(&g, -1, 0), NSPP_ERR_INVALID);
    assert_int_equal(nspp_graph_shortest_path(&g, 0, 1, route, 8, NULL, NULL), NSPP_ERR_INVALID);
    assert_int_equal(nspp_graph_shortest_path(&g, -1, 0, route, 8, NULL, NULL), NSPP_ERR_INVALID);
}

static void test_graph_capacity_exact_fit_and_one_over(void **state)
{
    (void)state;
    static nspp_graph_index route[NSPP_GRAPH_MAX_NODES];
    int nr = 0;
    nspp_graph_reset(&g);
    for (int i = 0; i < NSPP_GRAPH_MAX_NODES; i++)
        assert_int_equal(nspp_graph_add_node(&g, P(i, (i * 7) % 13)), NSPP_OK);
    assert_int_equal(nspp_graph_add_node(&g, P(0, 0)), NSPP_ERR_CAPACITY);
    assert_int_equal(g.n_nodes, NSPP_GRAPH_MAX_NODES);
    /* A chain through every node, then fill the links to the brim. */
    for (int i = 0; i + 1 < NSPP_GRAPH_MAX_NODES; i++)
        assert_int_equal(nspp_graph_add_link(&g, i, i + 1), NSPP_OK);
    while (g.n_links < NSPP_GRAPH_MAX_LINKS)
        assert_int_equal(nspp_graph_add_link(&g, g.n_links % 5, g.n_links % 5), NSPP_OK);
    assert_int_equal(nspp_graph_add_link(&g, 0, 1), NSPP_ERR_CAPACITY);
    assert_int_equal(g.n_links, NSPP_GRAPH_MAX_LINKS);
    /* Route of exactly max_route nodes fits; one fewer slot is a capacity error. */
    const int last = NSPP_GRAPH_MAX_NODES - 1;
    assert_int_equal(nspp_graph_shortest_path(&g, 0, last, route, NSPP_GRAPH_MAX_NODES, &nr, NULL), NSPP_OK);
    assert_int_equal(nr, NSPP_GRAPH_MAX_NODES);
    for (int i = 0; i < nr; i++)
        assert_int_equal(route[i], i);
    assert_int_equal(nspp_graph_shortest_path(&g, 0, last, route, NSPP_GRAPH_MAX_NODES - 1, &nr, NULL),
                     NSPP_ERR_CAPACITY);
    assert_int_equal(nr, 0);
}

static void test_graph_csr_degrees_match_link_list(void **state)
{
    (void)state;
    nspp_graph_reset(&g);
    for (int i = 0; i < 6; i++)
        nspp_graph_add_node(&g, P(i * 10, 0));
    nspp_graph_add_link(&g, 0, 1);
    nspp_graph_add_link(&g, 0, 2);
    nspp_graph_add_link(&g, 3, 0);
    nspp_graph_add_link(&g, 4, 4);
    nspp_graph_finish(&g);
    assert_int_equal(nspp_graph_degree(&g, 0), 3);
    assert_int_equal(nspp_graph_degree(&g, 1), 1);
    assert_int_equal(nspp_graph_degree(&g, 4), 2);
    assert_int_equal(nspp_graph_degree(&g, 5), 0);
    assert_int_equal(g.adj[g.off[0]], 1);
    assert_int_equal(g.adj[g.off[0] + 2], 3);
}

static bool sight_all(void *ctx, nspp_point a, nspp_point b)
{
    (void)ctx; (void)a; (void)b;
    return true;
}

static bool sight_none(void *ctx, nspp_point a, nspp_point b)
{
    (void)ctx; (void)a; (void)b;
    return false;
}

static void test_graph_any_angle_follows_sight(void **state)
{
    (void)state;
    static nspp_graph_index r1[NSPP_GRAPH_MAX_NODES], r2[NSPP_GRAPH_MAX_NODES];
    /* 12 x 12 lattice, 4-neighbour links, 10 px apart. */
    nspp_graph_reset(&g);
    for (int y = 0; y < 12; y++)
        for (int x = 0; x < 12; x++)
            nspp_graph_add_node(&g, P(10 * x, 10 * y));
    for (int y = 0; y < 12; y++)
        for (int x = 0; x < 12; x++) {
            if (x + 1 < 12) nspp_graph_add_link(&g, y * 12 + x, y * 12 + x + 1);
            if (y + 1 < 12) nspp_graph_add_link(&g, y * 12 + x, (y + 1) * 12 + x);
        }
    int n1 = 0, n2 = 0;
    float l1 = 0, l2 = 0;
    const int dst = 7 * 12 + 11;
    /* Everything visible: the straight distance, one jump. */
    assert_int_equal(nspp_graph_shortest_path_any_angle(&g, 0, dst, sight_all, NULL, r1, NSPP_GRAPH_MAX_NODES, &n1, &l1), NSPP_OK);
    assert_int_equal(n1, 2);
    assert_true(fabsf(l1 - sqrtf(110.0f * 110.0f + 70.0f * 70.0f)) < 1e-3f);
    /* Nothing visible: graph links only, the Manhattan length (the guide may pick
     * another of the equal lattice routes than plain Dijkstra). */
    assert_int_equal(nspp_graph_shortest_path_any_angle(&g, 0, dst, sight_none, NULL, r1, NSPP_GRAPH_MAX_NODES, &n1, &l1), NSPP_OK);
    assert_int_equal(nspp_graph_shortest_path(&g, 0, dst, r2, NSPP_GRAPH_MAX_NODES, &n2, &l2), NSPP_OK);
    assert_int_equal(n1, n2);
    for (int i = 0; i + 1 < n1; i++)
        assert_true(has_link(&g, r1[i], r1[i + 1]));
    assert_true(fabsf(l1 - 180.0f) < 1e-3f);
    assert_true(fabsf(l2 - 180.0f) < 1e-3f);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_graph_matches_bellman_ford_on_random_graphs),
        cmocka_unit_test(test_graph_equal_cost_routes_break_by_lower_id),
        cmocka_unit_test(test_graph_unreachable_is_no_path),
        cmocka_unit_test(test_graph_bad_ids_are_invalid),
        cmocka_unit_test(test_graph_capacity_exact_fit_and_one_over),
        cmocka_unit_test(test_graph_csr_degrees_match_link_list),
        cmocka_unit_test(test_graph_any_angle_follows_sight),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
