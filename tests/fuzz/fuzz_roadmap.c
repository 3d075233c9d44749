/* libFuzzer target: bytes -> nspp_roadmap_load (docs/scale.md#the-compiled-roadmap),
 * once as given and once with the length field and the CRC made to match (so the
 * checks behind the CRC are reached). A blob that loads has every index in range, and
 * a cost-to-go over it (Dijkstra on its links) runs when its bounds lie in the planner's
 * floor. Seeds: tests/fuzz/corpus/roadmap/ (testbed --compile-map of maps/fig12a.json). */
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <nspp/planner.h>
#include <nspp/roadmap.h>

static nspp_planner planner;
static nspp_roadmap_goal cg;
static int ready;
static const nspp_map k_map = {{0, 0, 880, 880}, NSPP_WORLD_RECT, NULL, 0};
static _Alignas(8) uint8_t buf[1 << 20];

static void fail(const char *what)
{
    fprintf(stderr, "fuzz_roadmap: %s\n", what);
    abort();
}

static void check(size_t len)
{
    nspp_roadmap rm;
    const nspp_status st = nspp_roadmap_load(&rm, buf, len);
    if (st != NSPP_OK) {
        if (st != NSPP_ERR_INVALID && st != NSPP_ERR_CONFIG && st != NSPP_ERR_CAPACITY)
            fail("undocumented status");
        if (rm.n_nodes != 0 || rm.pt != NULL)
            fail("a rejected blob left a view");
        return;
    }
    for (int u = 0; u < rm.n_nodes; u++)
        for (int k = (int)rm.off[u]; k < (int)rm.off[u + 1]; k++)
            if (rm.adj[k] >= (nspp_graph_index)rm.n_nodes)
                fail("neighbour out of range");
    for (int b = 0; b < NSPP_ROADMAP_BUCKETS * NSPP_ROADMAP_BUCKETS; b++)
        for (int u = (int)rm.bucket[b]; u < (int)rm.bucket[b + 1]; u++)
            if (nspp_roadmap_bucket(&rm, rm.pt[u]) != b)
                fail("node outside its bucket");
    if (rm.bounds.x0 >= 0 && rm.bounds.y0 >= 0 && rm.bounds.x1 <= 880 && rm.bounds.y1 <= 880) {
        const nspp_point goal = {440, 440};
        nspp_gvd_space sp;
        nspp_gvd_space_init(&sp, &k_map, nspp_planner_grid(&planner), NULL, 0, 22.0f, goal, goal);
        static nspp_graph_index work[NSPP_ROADMAP_GOAL_WORK(NSPP_ROADMAP_MAX_NODES)];
        const nspp_status gs = nspp_roadmap_goal_set(&rm, &cg, &sp, goal, 120.0f, work);
        if (gs != NSPP_OK && gs != NSPP_ERR_NO_PATH)
            fail("cost-to-go status");
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (!ready) {
        nspp_planner_def d = nspp_planner_def_default();
        d.window_px = 200.0f;
        if (nspp_planner_init(&planner, &d, &k_map) != NSPP_OK)
            fail("planner init");
        ready = 1;
    }
    if (size > sizeof buf)
        return 0;
    memcpy(buf, data, size);
    check(size);
    size_t len = size & ~(size_t)3;
    if (len >= NSPP_ROADMAP_BLOB_HEADER + 4u) {
        memcpy(buf, data, len);
        for (int i = 0; i < 4; i++)
            buf[8 + i] = (uint8_t)(len >> (8 * i));
        const uint32_t c = nspp_roadmap_crc32(buf, len - 4);
        for (int i = 0; i < 4; i++)
            buf[len - 4 + (size_t)i] = (uint8_t)(c >> (8 * i));
        check(len);
    }
    return 0;
}
