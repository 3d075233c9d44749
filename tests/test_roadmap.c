/* The compiled static roadmap (docs/scale.md#the-compiled-roadmap): build -> blob ->
 * load -> the same plans, point for point; every corrupted byte and every truncation of
 * a blob rejected; a blob with a valid CRC but bad contents handled (a status, in-range
 * arrays, never a crash: this file also runs under ASan+UBSan). */
#include "check.h"
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <nspp/geom.h>
#include <nspp/gvd.h>
#include <nspp/planner.h>
#include <nspp/roadmap.h>

#include "paper_maps.h" /* generated from maps/NAME.json (tools/gen_maps.c) */
#include "warehouse.h"  /* tools/warehouse.h: the floors of tools/gen_warehouse.sh */

#define WAREHOUSE_ROOM (NSPP_MAX_SITES >= 1024 && NSPP_GRID_MAX_CELLS >= 250000)

#if NSPP_ROADMAP_MAX_NODES > 0
static nspp_planner built, loaded;
#if WAREHOUSE_ROOM
static wh_floor wh;
#define BLOB_CAP (4u << 20)
#else
#define BLOB_CAP (256u << 10)
#endif
static _Alignas(8) uint8_t blob[BLOB_CAP];
static _Alignas(8) uint8_t copy[BLOB_CAP + 8];

#include "free_point.h"

/* Save the built planner's roadmap; the size query and a buffer one byte short fail. */
static size_t save(const nspp_planner *p)
{
    size_t len = 0;
    assert_int_equal(nspp_roadmap_save(&p->rm, NULL, 0, &len), NSPP_ERR_CAPACITY);
    assert_int_equal(len, nspp_roadmap_blob_size(&p->rm));
    assert_true(len <= BLOB_CAP);
    size_t len2 = 0;
    blob[len - 1] = 0xA5;
    assert_int_equal(nspp_roadmap_save(&p->rm, blob, len - 1, &len2), NSPP_ERR_CAPACITY);
    assert_int_equal(blob[len - 1], 0xA5); /* nothing written */
    assert_int_equal(nspp_roadmap_save(&p->rm, blob, BLOB_CAP, &len2), NSPP_OK);
    assert_int_equal(len2, len);
    return len;
}

/* The loaded view equals the built one field by field and array by array, and points
 * into the blob (used in place). */
static void assert_same_roadmap(const nspp_roadmap *a, const nspp_roadmap *b, const uint8_t *buf, size_t len)
{
    assert_int_equal(a->n_nodes, b->n_nodes);
    assert_int_equal(a->n_links, b->n_links);
    assert_true(a->clear_px == b->clear_px && a->radius_px == b->radius_px && a->margin_px == b->margin_px);
    assert_int_equal(a->cell_px, b->cell_px);
    assert_int_equal(a->map_key, b->map_key);
    assert_memory_equal(&a->bounds, &b->bounds, sizeof a->bounds);
    assert_int_equal(a->bucket_w, b->bucket_w);
    assert_int_equal(a->bucket_h, b->bucket_h);
    assert_memory_equal(a->pt, b->pt, sizeof a->pt[0] * (size_t)a->n_nodes);
    assert_memory_equal(a->bucket, b->bucket, sizeof a->bucket[0] * (NSPP_ROADMAP_BUCKETS * NSPP_ROADMAP_BUCKETS + 1));
    assert_memory_equal(a->off, b->off, sizeof a->off[0] * (size_t)(a->n_nodes + 1));
    assert_memory_equal(a->adj, b->adj, sizeof a->adj[0] * (size_t)(2 * a->n_links));
    const uint8_t *p = (const uint8_t *)b->pt, *q = (const uint8_t *)b->adj;
    assert_true(p >= buf && p < buf + len && q >= buf && q <= buf + len);
}

/* Build, save, load, plan: every paper map, window 120 px (most legs spliced). */
static void test_roadmap_round_trip_paper_maps(void **state)
{
    (void)state;
    int plans = 0, spliced = 0;
    for (int s = 0; s < PM_N_SCENARIOS; s++) {
        nspp_map m = pm_map(&pm_scenarios[s]);
        nspp_planner_def def = nspp_planner_def_default();
        def.window_px = 120.0f;
        assert_int_equal(nspp_planner_init(&built, &def, &m), NSPP_OK);
        const size_t len = save(&built);
        nspp_roadmap rm;
        assert_int_equal(nspp_roadmap_load(&rm, blob, len), NSPP_OK);
        assert_same_roadmap(&built.rm, &rm, blob, len);
        def.roadmap = &rm;
        assert_int_equal(nspp_planner_init(&loaded, &def, &m), NSPP_OK);
        assert_true(loaded.rm.pt == rm.pt); /* no copy */
        int counts[3] = {0, 0, 0};
        plans += same_plans(&built, &loaded, &m, 16, 31u + (uint32_t)s, counts);
        spliced += counts[0];
        if (s == 0)
            printf("  %s: %d roadmap nodes, %d links, blob %zu bytes\n", pm_scenarios[s].name, rm.n_nodes, rm.n_links,
                   len);
    }
    printf("  paper maps: %d plans equal point for point, %d of them spliced\n", plans, spliced);
    assert_true(plans >= 8 * PM_N_SCENARIOS);
    assert_true(spliced > 0);
}

/* A roadmap compiled for another radius, margin, cell or map is refused at init. */
static void test_roadmap_config_mismatch_refused(void **state)
{
    (void)state;
    nspp_map m = pm_map(&pm_scenarios[0]);
    nspp_planner_def def = nspp_planner_def_default();
    def.window_px = 120.0f;
    assert_int_equal(nspp_planner_init(&built, &def, &m), NSPP_OK);
    const size_t len = save(&built);
    nspp_roadmap rm;
    assert_int_equal(nspp_roadmap_load(&rm, blob, len), NSPP_OK);
    def.roadmap = &rm;
    nspp_planner_def d2 = def;
    d2.radius_px = 18.0f;
    assert_int_equal(nspp_planner_init(&loaded, &d2, &m), NSPP_ERR_CONFIG);
    d2 = def;
    d2.margin_px = 3.0f;
    assert_int_equal(nspp_planner_init(&loaded, &d2, &m), NSPP_ERR_CONFIG);
    d2 = def;
    d2.cell_px = 5;
    assert_int_equal(nspp_planner_init(&loaded, &d2, &m), NSPP_ERR_CONFIG);
    d2 = def;
    d2.edge_spacing_px = 30.0f;
    assert_int_equal(nspp_planner_init(&loaded, &d2, &m), NSPP_ERR_CONFIG);
    if (PM_N_SCENARIOS > 1) {
        nspp_map m2 = pm_map(&pm_scenarios[1]);
        if (m2.n_obstacles != m.n_obstacles || nspp_roadmap_map_key(&m2, 40.0f, 80.0f) != nspp_roadmap_map_key(&m, 40.0f, 80.0f))
            assert_int_equal(nspp_planner_init(&loaded, &def, &m2), NSPP_ERR_CONFIG);
    }
    /* One vertex moved by 1 px: another key. */
    static nspp_polygon obs[NSPP_MAX_OBSTACLES];
    static nspp_point v0[NSPP_MAX_POLY_VERTICES];
    memcpy(obs, m.obstacles, sizeof obs[0] * (size_t)m.n_obstacles);
    memcpy(v0, obs[0].v, sizeof v0[0] * (size_t)obs[0].n);
    v0[0].x += 1;
    obs[0].v = v0;
    nspp_map m3 = m;
    m3.obstacles = obs;
    assert_int_equal(nspp_planner_init(&loaded, &def, &m3), NSPP_ERR_CONFIG);
    assert_int_equal(nspp_planner_init(&loaded, &def, &m), NSPP_OK);
}

/* Load a copy of blob[0 .. len) with byte k XOR x, the CRC optionally recomputed. Any
 * status; when OK, the view is in range (what the planner relies on). */
static nspp_status load_mutant(size_t len, size_t k, uint8_t x, bool fix_crc)
{
    memcpy(copy, blob, len);
    copy[k] ^= x;
    if (fix_crc && k < len - 4) {
        const uint32_t c = nspp_roadmap_crc32(copy, len - 4);
        for (int i = 0; i < 4; i++)
            copy[len - 4 + (size_t)i] = (uint8_t)(c >> (8 * i));
    }
    nspp_roadmap rm;
    const nspp_status st = nspp_roadmap_load(&rm, copy, len);
    if (st != NSPP_OK) {
        assert_int_equal(rm.n_nodes, 0);
        assert_null(rm.pt);
        return st;
    }
    for (int u = 0; u < rm.n_nodes; u++)
        for (int e = (int)rm.off[u]; e < (int)rm.off[u + 1]; e++)
            assert_true(rm.adj[e] < (nspp_graph_index)rm.n_nodes);
    for (int b = 0; b < NSPP_ROADMAP_BUCKETS * NSPP_ROADMAP_BUCKETS; b++)
        for (int u = (int)rm.bucket[b]; u < (int)rm.bucket[b + 1]; u++)
            assert_int_equal(nspp_roadmap_bucket(&rm, rm.pt[u]), b);
    return st;
}

static void put_u32(uint8_t *b, uint32_t v)
{
    for (int i = 0; i < 4; i++)
        b[i] = (uint8_t)(v >> (8 * i));
}

/* Every byte of a small blob corrupted (three patterns): the CRC rejects each; with the
 * CRC recomputed, each is rejected by a check or loads into an in-range view; every
 * truncation is rejected; the named checks give their statuses. */
static void test_roadmap_corrupt_and_truncated_blobs(void **state)
{
    (void)state;
    nspp_map m = pm_map(&pm_scenarios[0]);
    nspp_planner_def def = nspp_planner_def_default();
    def.window_px = 120.0f;
    assert_int_equal(nspp_planner_init(&built, &def, &m), NSPP_OK);
    const size_t len = save(&built);
    static const uint8_t pattern[3] = {0x01, 0x80, 0xFF};
    int rejected_crc = 0, rejected_checks = 0, loaded_ok = 0;
    /* Every byte at the default capacities; every 61st at the warehouse ones (their
     * 64 x 64 bucket index makes the blob ten times longer, the same code). */
    const size_t stride = WAREHOUSE_ROOM ? 61u : 1u;
    for (size_t k = 0; k < len; k += stride)
        for (int x = 0; x < 3; x++) {
            assert_int_not_equal(load_mutant(len, k, pattern[x], false), NSPP_OK);
            rejected_crc++;
            if (k < len - 4) {
                if (load_mutant(len, k, pattern[x], true) == NSPP_OK)
                    loaded_ok++;
                else
                    rejected_checks++;
            }
        }
    printf("  blob %zu bytes: %d corruptions rejected by the CRC; CRC recomputed: %d rejected by a check, %d in range\n",
           len, rejected_crc, rejected_checks, loaded_ok);
    /* Every header byte but the configuration record (radius, margin, cell, key, capacities) is checked. */
    assert_true(rejected_checks > 0);
    nspp_roadmap rm;
    for (size_t n = 0; n < len; n += (n < 96 || n + 96 > len) ? 1u : stride)
        assert_int_not_equal(nspp_roadmap_load(&rm, blob, n), NSPP_OK);
    assert_int_equal(nspp_roadmap_load(&rm, NULL, 0), NSPP_ERR_INVALID);
    /* Named checks, each on a copy with its CRC fixed. */
    memcpy(copy, blob, len);
    assert_int_equal(load_mutant(len, 0, 0x20, true), NSPP_ERR_INVALID);  /* magic */
    assert_int_equal(load_mutant(len, 4, 0x02, true), NSPP_ERR_CONFIG);   /* version */
    assert_int_equal(load_mutant(len, 6, 0x06, true), NSPP_ERR_CONFIG);   /* graph id width */
    assert_int_equal(load_mutant(len, 7, 0x01, true), NSPP_ERR_CONFIG);   /* buckets per side */
    assert_int_equal(load_mutant(len, 8, 0x04, true), NSPP_ERR_INVALID);  /* total length */
    assert_int_equal(load_mutant(len, 15, 0x40, true), NSPP_ERR_CAPACITY); /* node count */
    assert_int_equal(load_mutant(len, 12, 0x01, true), NSPP_ERR_INVALID); /* node count: length mismatch */
    /* A neighbour id out of range (the last adj entry set to n_nodes). */
    {
        const size_t at = len - 4 - sizeof(nspp_graph_index) - ((len - 4 - NSPP_ROADMAP_BLOB_HEADER -
                                                                  8u * (size_t)built.rm.n_nodes -
                                                                  sizeof(nspp_graph_index) *
                                                                      ((size_t)NSPP_ROADMAP_BUCKETS * NSPP_ROADMAP_BUCKETS +
                                                                       1u + (size_t)built.rm.n_nodes + 1u +
                                                                       2u * (size_t)built.rm.n_links)));
        memcpy(copy, blob, len);
        const uint32_t n = (uint32_t)built.rm.n_nodes;
        for (size_t i = 0; i < sizeof(nspp_graph_index); i++)
            copy[at + i] = (uint8_t)(n >> (8 * i));
        put_u32(copy + len - 4, nspp_roadmap_crc32(copy, len - 4));
        assert_int_equal(nspp_roadmap_load(&rm, copy, len), NSPP_ERR_INVALID);
    }
    /* Misaligned: the same bytes one past an aligned address. */
    memcpy(copy + 1, blob, len);
    assert_int_equal(nspp_roadmap_load(&rm, copy + 1, len), NSPP_ERR_INVALID);
    memcpy(copy, blob, len);
    assert_int_equal(nspp_roadmap_load(&rm, copy, len), NSPP_OK);
    /* A planner without a window has no roadmap to save. */
    def.window_px = 0.0f;
    assert_int_equal(nspp_planner_init(&built, &def, &m), NSPP_OK);
    size_t n0 = 0;
    assert_int_equal(nspp_roadmap_save(&built.rm, blob, BLOB_CAP, &n0), NSPP_ERR_INVALID);
    /* The CRC itself: "123456789" -> 0xCBF43926. */
    assert_int_equal(nspp_roadmap_crc32((const uint8_t *)"123456789", 9), 0xCBF43926u);
}

/* The RAM a roadmap from flash saves: the store the planner no longer needs. */
static void test_roadmap_sizes(void **state)
{
    (void)state;
    printf("  sizeof(nspp_planner) %zu bytes, of it the roadmap store %zu (saved with NSPP_ROADMAP_BUILD 0), "
           "the view %zu\n",
           sizeof(nspp_planner), sizeof(nspp_roadmap_store), sizeof(nspp_roadmap));
    assert_true(sizeof(nspp_roadmap_store) >= sizeof(nspp_point) * NSPP_ROADMAP_MAX_NODES);
}

#if WAREHOUSE_ROOM
/* The 2000 px warehouse floor, window 300 px: round trip, then long legs across it
 * (spliced) and short ones, the same plans point for point. */
static void test_roadmap_round_trip_warehouse(void **state)
{
    (void)state;
    wh_make_floor(2000, &wh);
    nspp_planner_def def = nspp_planner_def_default();
    def.window_px = 300.0f;
    assert_int_equal(nspp_planner_init(&built, &def, &wh.map), NSPP_OK);
    const size_t len = save(&built);
    nspp_roadmap rm;
    assert_int_equal(nspp_roadmap_load(&rm, blob, len), NSPP_OK);
    assert_same_roadmap(&built.rm, &rm, blob, len);
    def.roadmap = &rm;
    assert_int_equal(nspp_planner_init(&loaded, &def, &wh.map), NSPP_OK);
    int counts[3] = {0, 0, 0};
    const int plans = same_plans(&built, &loaded, &wh.map, 16, 77u, counts);
    const int spliced = counts[0];
    printf("  warehouse 2000 px: %d roadmap nodes, %d links, blob %zu bytes; %d plans equal, %d spliced\n",
           rm.n_nodes, rm.n_links, len, plans, spliced);
    assert_true(plans >= 12);
    assert_true(spliced >= 6);
}
#endif
#endif /* NSPP_ROADMAP_MAX_NODES > 0 */

int main(void)
{
#if NSPP_ROADMAP_MAX_NODES > 0
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_roadmap_round_trip_paper_maps),
        cmocka_unit_test(test_roadmap_config_mismatch_refused),
        cmocka_unit_test(test_roadmap_corrupt_and_truncated_blobs),
        cmocka_unit_test(test_roadmap_sizes),
#if WAREHOUSE_ROOM
        cmocka_unit_test(test_roadmap_round_trip_warehouse),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
#else
    return 0;
#endif
}
