/* Shared by test_roadmap.c and test_floor.c: seeded random points of a map that keep the
 * static clearance of radius 20 + margin 2 (the defaults) plus 4 px, and 8 px more than
 * that from every disk d[0 .. nd). */
#ifndef NSPP_TEST_FREE_POINT_H
#define NSPP_TEST_FREE_POINT_H

#include <math.h>
#include <stdbool.h>
#include <stdint.h>

#include <nspp/gvd.h>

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

#endif
