/* Warehouse floors for the scale tests and bench (docs/scale.md): the layout of
 * tools/gen_warehouse.sh — racks 200 x 60 px in rows separated by 120 px aisles, a 120 px
 * aisle along every wall — and its crossing pattern of robots: the C twin of that
 * script. Header-only, included (as "warehouse.h", -Itools) by tests/test_scale.c,
 * tests/test_planner.c and bench/bench_scale.c, so tests and bench share it without
 * including each other's files. */
#ifndef WAREHOUSE_H
#define WAREHOUSE_H

#include <string.h>

#include <nspp/fleet.h>

#define WH_RW 200
#define WH_RH 60
#define WH_AISLE 120
#define WH_EDGE 120
#define WH_MAX_RACKS NSPP_MAX_OBSTACLES
#define WH_MAX_AISLES 256

typedef struct wh_floor {
    nspp_map map;
    int n_racks, n_aisles;
    int aisle_y[WH_MAX_AISLES]; /* centres of the horizontal aisles, north first */
    nspp_point pts[WH_MAX_RACKS][4];
    nspp_polygon racks[WH_MAX_RACKS];
} wh_floor;

/* A S x S px floor into *f (large: give it static storage). */
static inline void wh_make_floor(int S, wh_floor *f)
{
    const int nc = (S - 2 * WH_EDGE - WH_RW) / (WH_RW + WH_AISLE) + 1;
    const int nr = (S - 2 * WH_EDGE - WH_RH) / (WH_RH + WH_AISLE) + 1;
    int n = 0;
    for (int r = 0; r < nr; r++)
        for (int c = 0; c < nc && n < WH_MAX_RACKS; c++, n++) {
            const int x = WH_EDGE + c * (WH_RW + WH_AISLE), y = WH_EDGE + r * (WH_RH + WH_AISLE);
            const nspp_point p[4] = {{x, y}, {x + WH_RW, y}, {x + WH_RW, y + WH_RH}, {x, y + WH_RH}};
            memcpy(f->pts[n], p, sizeof p);
            f->racks[n].v = f->pts[n];
            f->racks[n].n = 4;
        }
    f->n_racks = n;
    f->n_aisles = 0;
    f->aisle_y[f->n_aisles++] = WH_EDGE / 2;
    for (int r = 0; r < nr && f->n_aisles < WH_MAX_AISLES; r++) {
        const int y = WH_EDGE + r * (WH_RH + WH_AISLE) + WH_RH + WH_AISLE / 2;
        if (y <= S - WH_EDGE / 2)
            f->aisle_y[f->n_aisles++] = y;
    }
    f->map = (nspp_map){{0, 0, S, S}, NSPP_WORLD_RECT, f->racks, n};
}

/* N robots (even) of tools/gen_warehouse.sh's crossing pattern: N/2 start in the west
 * wall aisle, N/2 in the east one (two columns 60 px apart per side), and robot j of one
 * side swaps places with robot m-1-j of the other. Returns N, or 0 when the floor has
 * too few slots. */
static inline int wh_make_robots(const wh_floor *f, int N, nspp_robot_def *rd)
{
    const int S = f->map.bounds.x1, m = N / 2;
    if (m > 2 * f->n_aisles)
        return 0;
    for (int k = 0; k < m; k++) {
        const int j = m - 1 - k;
        const float xk = (float)(30 + 60 * (k / f->n_aisles)), xj = (float)(30 + 60 * (j / f->n_aisles));
        const float yk = (float)f->aisle_y[k % f->n_aisles], yj = (float)f->aisle_y[j % f->n_aisles];
        rd[k] = (nspp_robot_def){k + 1, 20.0f, {xk, yk}, {(float)S - xj, yj}, 0.0f, 100.0f, 0, 0.0f};
        rd[m + k] = (nspp_robot_def){m + k + 1, 20.0f, {(float)S - xk, yk}, {xj, yj}, NSPP_PI, 100.0f, 0, 0.0f};
    }
    return N;
}

#endif
