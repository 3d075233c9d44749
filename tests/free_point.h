/* Shared by test_roadmap.c and test_floor.c (after check.h): seeded random points of a
 * map that keep the static clearance of radius 20 + margin 2 (the defaults) plus 4 px,
 * and 8 px more than that from every disk d[0 .. nd); and the comparison of a built
 * planner's plans with those of one initialised from its saved blobs. */
#ifndef NSPP_TEST_FREE_POINT_H
#define NSPP_TEST_FREE_POINT_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>

#include <nspp/gvd.h>
#include <nspp/planner.h>

static const float CLEAR = 22.0f; /* radius 20 + margin 2 (defaults) */

static uint32_t lcg(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}

static nspp_point free_point(const nspp_map *m, const nspp_disk *d, int nd, uint32_t *seed)
{
    for (;;) {
        const nspp_point q = {m->bounds.x0 + (int32_t)(lcg(seed) % (uint32_t)(m->bounds.x1 - m->bounds.x0)),
                              m->bounds.y0 + (int32_t)(lcg(seed) % (uint32_t)(m->bounds.y1 - m->bounds.y0))};
        if (nspp_gvd_static_clearance(m, nspp_vec_of(q)) < CLEAR + 4.0)
            continue;
        bool ok = true;
        for (int j = 0; j < nd; j++)
            ok = ok && hypot(q.x - d[j].c.x, q.y - d[j].c.y) > d[j].r + CLEAR + 8.0;
        if (ok)
            return q;
    }
}

/* Plans from both planners (a_pl built, b_pl from its blobs) on the same seeded legs and views (0 to 3 disks): equal
 * status, statistics and points. Returns the plans that succeeded; counts[0..2] += the
 * spliced, windowed and full-diagram ones among them (straight segments not counted). */
static int same_plans(nspp_planner *a_pl, nspp_planner *b_pl, const nspp_map *m, int trials, uint32_t seed,
                      int counts[3])
{
    int ok = 0;
    for (int trial = 0; trial < trials; trial++) {
        nspp_disk d[3];
        const int nd = trial % 4;
        for (int j = 0; j < nd; j++)
            d[j] = (nspp_disk){nspp_vec_of(free_point(m, d, j, &seed)), 20.0f};
        const nspp_point a = free_point(m, d, nd, &seed), b = free_point(m, d, nd, &seed);
        const nspp_view v = {d, nd, NULL};
        nspp_path p0, p1;
        const nspp_status s0 = nspp_planner_plan(a_pl, &v, a, b, &p0);
        assert_int_equal(nspp_planner_plan(b_pl, &v, a, b, &p1), s0);
        const nspp_planner_stats *t0 = nspp_planner_stats_get(a_pl), *t1 = nspp_planner_stats_get(b_pl);
        assert_int_equal(t1->spliced, t0->spliced);
        assert_int_equal(t1->windowed, t0->windowed);
        assert_int_equal(t1->n_sites, t0->n_sites);
        if (s0 != NSPP_OK)
            continue;
        ok++;
        counts[t0->spliced ? 0 : t0->windowed ? 1 : 2] += !t0->straight;
        assert_int_equal(p1.n, p0.n);
        assert_memory_equal(p1.p, p0.p, sizeof p0.p[0] * (size_t)p0.n);
    }
    return ok;
}

#endif
