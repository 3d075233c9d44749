/* The compiled floor (docs/scale.md#the-compiled-floor): a windowed planner built on
 * this machine -> its roadmap blob and its floor blob -> a planner given both, which
 * rasterises nothing and places no site (its grid reads the blob's words in place) ->
 * the same plans, point for point: spliced, windowed and full-diagram ones. Every
 * flipped byte and every truncation of a floor blob rejected; a floor for another
 * radius, cell or map refused at init. Also under ASan+UBSan. */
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

#if NSPP_PLANNER_FLOOR
static nspp_planner built, loaded;
#if WAREHOUSE_ROOM
static wh_floor wh;
#define BLOB_CAP (4u << 20)
#else
#define BLOB_CAP (256u << 10)
#endif
static _Alignas(8) uint8_t rblob[BLOB_CAP];
static _Alignas(8) uint8_t fblob[BLOB_CAP];
#if !WAREHOUSE_ROOM
static _Alignas(8) uint8_t mutant[BLOB_CAP];
#endif

#include "free_point.h"

/* Both blobs of `built`; the floor's size query and a buffer one byte short fail. */
static void save_both(size_t *rlen, size_t *flen)
{
    assert_int_equal(nspp_roadmap_save(&built.rm, rblob, BLOB_CAP, rlen), NSPP_OK);
    assert_int_equal(nspp_planner_floor_save(&built, NULL, 0, flen), NSPP_ERR_CAPACITY);
    assert_true(*flen <= BLOB_CAP);
    size_t len2 = 0;
    fblob[*flen - 1] = 0xA5;
    assert_int_equal(nspp_planner_floor_save(&built, fblob, *flen - 1, &len2), NSPP_ERR_CAPACITY);
    assert_int_equal(fblob[*flen - 1], 0xA5); /* nothing written */
    assert_int_equal(nspp_planner_floor_save(&built, fblob, BLOB_CAP, &len2), NSPP_OK);
    assert_int_equal(len2, *flen);
}

/* `loaded` from the two blobs: its grid and sites are views into the floor blob. */
static void init_loaded(const nspp_map *m, nspp_planner_def def, size_t rlen, size_t flen, nspp_roadmap *rm,
                        nspp_floor *fl)
{
    assert_int_equal(nspp_roadmap_load(rm, rblob, rlen), NSPP_OK);
    assert_int_equal(nspp_floor_load(fl, fblob, flen), NSPP_OK);
    assert_int_equal(fl->n_sites, built.n_static_sites);
    assert_memory_equal(fl->site, built.sites, sizeof built.sites[0] * (size_t)fl->n_sites);
    def.roadmap = rm;
    def.floor = fl;
    assert_int_equal(nspp_planner_init(&loaded, &def, m), NSPP_OK);
    assert_true(loaded.grid.ext == fl->words); /* read in place, no copy */
    assert_true((const uint8_t *)fl->words > fblob && (const uint8_t *)fl->words < fblob + flen);
    assert_int_equal(loaded.n_static_sites, built.n_static_sites);
    int32_t nw = 0;
    const uint32_t *w = nspp_grid_static_words(&built.grid, &nw);
    assert_int_equal(nw, fl->n_words);
    assert_memory_equal(w, fl->words, 4u * (size_t)nw);
}

static void round_trip(const nspp_map *m, float window_px, int trials, uint32_t seed, int counts[3], int *plans)
{
    nspp_planner_def def = nspp_planner_def_default();
    def.window_px = window_px;
    assert_int_equal(nspp_planner_init(&built, &def, m), NSPP_OK);
    size_t rlen = 0, flen = 0;
    save_both(&rlen, &flen);
    static nspp_roadmap rm;
    static nspp_floor fl;
    init_loaded(m, def, rlen, flen, &rm, &fl);
    *plans += same_plans(&built, &loaded, m, trials, seed, counts);
}

/* docs/scale.md#shared-static-layer: `loaded` on a view of `built`'s own static layer
 * (nspp_planner_floor_view) and its roadmap, as the later agents of a fleet: its grid
 * reads built's words and its windows built's sites in place, and every plan is built's. */
static void view_trip(const nspp_map *m, float window_px, int trials, uint32_t seed, int counts[3], int *plans)
{
    nspp_planner_def def = nspp_planner_def_default();
    def.window_px = window_px;
    assert_int_equal(nspp_planner_init(&built, &def, m), NSPP_OK);
    static nspp_floor fl;
    assert_int_equal(nspp_planner_floor_view(&built, &fl), NSPP_OK);
    int32_t nw = 0;
    const uint32_t *w = nspp_grid_static_words(&built.grid, &nw);
    assert_ptr_equal(fl.words, w);
    assert_int_equal(fl.n_words, nw);
    assert_ptr_equal(fl.site, built.sites);
    assert_int_equal(fl.n_sites, built.n_static_sites);
    def.roadmap = &built.rm;
    def.floor = &fl;
    assert_int_equal(nspp_planner_init(&loaded, &def, m), NSPP_OK);
    assert_ptr_equal(loaded.grid.ext, w); /* no copy, nothing rasterised */
    assert_ptr_equal(loaded.rm.pt, built.rm.pt);
    assert_int_equal(loaded.n_static_sites, built.n_static_sites);
    *plans += same_plans(&built, &loaded, m, trials, seed, counts);
    /* A planner without a window has no bucket index to view. */
    def = nspp_planner_def_default();
    assert_int_equal(nspp_planner_init(&built, &def, m), NSPP_OK);
    fl.n_sites = 7;
    assert_int_equal(nspp_planner_floor_view(&built, &fl), NSPP_ERR_INVALID);
    assert_null(fl.words);
    assert_int_equal(fl.n_sites, 0);
}

#if !WAREHOUSE_ROOM
typedef void (*trip_fn)(const nspp_map *m, float window_px, int n, uint32_t seed, int counts[3], int *plans);

/* One trip check over every paper map at windows of 120 px (most legs spliced) and
 * 400 px (windowed, and the full diagram where the window covers the floor), 16 legs
 * each from the seeds seed120 + s and seed400 + s: every kind of diagram is met and
 * every plan equal point for point. */
static void paper_maps_at_two_windows(trip_fn trip, uint32_t seed120, uint32_t seed400, const char *what)
{
    int plans = 0, counts[3] = {0, 0, 0};
    for (int s = 0; s < PM_N_SCENARIOS; s++) {
        const nspp_map m = pm_map(&pm_scenarios[s]);
        trip(&m, 120.0f, 16, seed120 + (uint32_t)s, counts, &plans);
        trip(&m, 400.0f, 16, seed400 + (uint32_t)s, counts, &plans);
    }
    printf("  %s: %d plans equal point for point (%d spliced, %d windowed, %d full)\n", what, plans, counts[0],
           counts[1], counts[2]);
    assert_true(plans >= 16 * PM_N_SCENARIOS);
    assert_true(counts[0] > 0 && counts[1] > 0 && counts[2] > 0);
}
#endif

#if !WAREHOUSE_ROOM
/* Every paper map on a view of a built planner's static layer, at windows of 120 and
 * 400 px: the same plans. */
static void test_floor_view_of_a_built_planner_plans_the_same(void **state)
{
    (void)state;
    paper_maps_at_two_windows(view_trip, 131u, 157u, "paper maps on a floor view");
}
#else
/* The 2 000 px warehouse on a view of a built planner's static layer, window 300 px. */
static void test_floor_view_of_a_built_planner_plans_the_same(void **state)
{
    (void)state;
    wh_make_floor(2000, &wh);
    int plans = 0, counts[3] = {0, 0, 0};
    view_trip(&wh.map, 300.0f, 16, 177u, counts, &plans);
    printf("  warehouse 2000 px on a floor view: %d plans equal (%d spliced, %d windowed, %d full)\n", plans,
           counts[0], counts[1], counts[2]);
    assert_true(plans >= 12);
    assert_true(counts[0] >= 6);
}
#endif

#if !WAREHOUSE_ROOM
/* Every paper map at windows of 120 px (most legs spliced) and 400 px (windowed,
 * and the full diagram where the window covers the floor). */
static void test_floor_round_trip_paper_maps(void **state)
{
    (void)state;
    paper_maps_at_two_windows(round_trip, 31u, 57u, "paper maps");
}

#endif

/* A floor for another radius, cell, map, or given without a window, is refused. */
static void test_floor_config_mismatch_refused(void **state)
{
    (void)state;
    const nspp_map m = pm_map(&pm_scenarios[0]);
    nspp_planner_def def = nspp_planner_def_default();
    def.window_px = 120.0f;
    assert_int_equal(nspp_planner_init(&built, &def, &m), NSPP_OK);
    size_t rlen = 0, flen = 0;
    save_both(&rlen, &flen);
    nspp_roadmap rm;
    nspp_floor fl;
    assert_int_equal(nspp_roadmap_load(&rm, rblob, rlen), NSPP_OK);
    assert_int_equal(nspp_floor_load(&fl, fblob, flen), NSPP_OK);
    nspp_planner_def d = def;
    d.roadmap = &rm;
    d.floor = &fl;
    assert_int_equal(nspp_planner_init(&loaded, &d, &m), NSPP_OK);
    nspp_floor other = fl;
    other.radius_px = 21.0f;
    d.floor = &other;
    assert_int_equal(nspp_planner_init(&loaded, &d, &m), NSPP_ERR_CONFIG);
    other = fl;
    other.cell_px = 5;
    assert_int_equal(nspp_planner_init(&loaded, &d, &m), NSPP_ERR_CONFIG);
    other = fl;
    other.map_key ^= 1u;
    assert_int_equal(nspp_planner_init(&loaded, &d, &m), NSPP_ERR_CONFIG);
    d.floor = &fl;
    const nspp_map m2 = pm_map(&pm_scenarios[1]);
    assert_int_equal(nspp_planner_init(&loaded, &d, &m2), NSPP_ERR_CONFIG);
    d.window_px = 0.0f;
    d.roadmap = NULL;
    assert_int_equal(nspp_planner_init(&loaded, &d, &m), NSPP_ERR_INVALID);
}

#if !WAREHOUSE_ROOM
/* Every byte flipped (three ways) and every truncation rejected; with the CRC
 * recomputed, out-of-range contents rejected or loaded in range. */
static void test_floor_corrupt_and_truncated_blobs(void **state)
{
    (void)state;
    const nspp_map m = pm_map(&pm_scenarios[0]);
    nspp_planner_def def = nspp_planner_def_default();
    def.window_px = 120.0f;
    assert_int_equal(nspp_planner_init(&built, &def, &m), NSPP_OK);
    size_t rlen = 0, flen = 0;
    save_both(&rlen, &flen);
    nspp_floor fl;
    static const uint8_t xs[3] = {0x01, 0x80, 0xFF};
    int rejected = 0, total = 0;
    for (size_t k = 0; k < flen; k++)
        for (int x = 0; x < 3; x++) {
            memcpy(mutant, fblob, flen);
            mutant[k] ^= xs[x];
            total++;
            if (nspp_floor_load(&fl, mutant, flen) != NSPP_OK) {
                rejected++;
                assert_int_equal(fl.n_sites, 0);
                assert_null(fl.words);
            }
        }
    assert_int_equal(rejected, total);
    for (size_t len = 0; len < flen; len++)
        assert_int_not_equal(nspp_floor_load(&fl, fblob, len), NSPP_OK);
    /* Bad contents behind a good CRC: an order id past the sites, a site off the floor. */
    assert_int_equal(nspp_floor_load(&fl, fblob, flen), NSPP_OK);
    const size_t order_at = NSPP_FLOOR_BLOB_HEADER + 4u * (size_t)fl.n_words + 8u * (size_t)built.n_static_sites +
                            sizeof(nspp_graph_index) * (NSPP_ROADMAP_BUCKETS * NSPP_ROADMAP_BUCKETS + 1u);
    memcpy(mutant, fblob, flen);
    mutant[order_at] = 0xFF;
    mutant[order_at + 1] = 0xFF;
    const uint32_t crc = nspp_roadmap_crc32(mutant, flen - 4);
    for (int k = 0; k < 4; k++)
        mutant[flen - 4 + (size_t)k] = (uint8_t)(crc >> (8 * k));
    assert_int_equal(nspp_floor_load(&fl, mutant, flen), NSPP_ERR_INVALID);
    assert_int_equal(nspp_floor_load(&fl, fblob + 1, flen - 1), NSPP_ERR_INVALID);
    memcpy(mutant, fblob, flen);
    mutant[6] = (uint8_t)(sizeof(nspp_graph_index) == 2 ? 4 : 2); /* id width */
    const uint32_t crc2 = nspp_roadmap_crc32(mutant, flen - 4);
    for (int k = 0; k < 4; k++)
        mutant[flen - 4 + (size_t)k] = (uint8_t)(crc2 >> (8 * k));
    assert_int_equal(nspp_floor_load(&fl, mutant, flen), NSPP_ERR_CONFIG);
    printf("  fig12a-size floor: %zu bytes, %d of %d flipped bytes rejected\n", flen, rejected, total);
}
#endif

#if WAREHOUSE_ROOM
/* The 2000 px warehouse floor, window 300 px. */
static void test_floor_round_trip_warehouse(void **state)
{
    (void)state;
    wh_make_floor(2000, &wh);
    int plans = 0, counts[3] = {0, 0, 0};
    round_trip(&wh.map, 300.0f, 16, 77u, counts, &plans);
    printf("  warehouse 2000 px: %d plans equal (%d spliced, %d windowed, %d full)\n", plans, counts[0], counts[1],
           counts[2]);
    assert_true(plans >= 12);
    assert_true(counts[0] >= 6);
}
#endif
#endif /* NSPP_PLANNER_FLOOR */

int main(void)
{
#if NSPP_PLANNER_FLOOR
    /* At the warehouse capacities (test_floor_warehouse) the warehouse floor only: the
     * paper maps and the corrupted blobs are the default build's (test_floor). */
    const struct CMUnitTest tests[] = {
#if WAREHOUSE_ROOM
        cmocka_unit_test(test_floor_round_trip_warehouse),
        cmocka_unit_test(test_floor_view_of_a_built_planner_plans_the_same),
        cmocka_unit_test(test_floor_config_mismatch_refused),
#else
        cmocka_unit_test(test_floor_round_trip_paper_maps),
        cmocka_unit_test(test_floor_view_of_a_built_planner_plans_the_same),
        cmocka_unit_test(test_floor_config_mismatch_refused),
        cmocka_unit_test(test_floor_corrupt_and_truncated_blobs),
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
#else
    return 0;
#endif
}
