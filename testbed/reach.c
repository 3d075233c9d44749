/* Load-time reachability check (see reach.h). The planner decides; the grid's free
 * regions confirm a true separation and say which end is cut off. */
#include "reach.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <nspp/grid.h>
#include <nspp/planner.h>

/* The end whose free region is smaller than this fraction of the other end's is the one
 * cut off; closer sizes (a wall across the floor) cut the leg. */
#define TB_REACH_POCKET_RATIO 0.5

typedef struct regions {
    int32_t *label; /* per cell: region id, -1 blocked */
    long *size;     /* cells per region */
    int n;
} regions;

/* 4-connected free regions of the planner's static grid (the cells its segment test
 * accepts: a path between two regions would cross a blocked cell). */
static int label_regions(const nspp_grid *g, regions *r)
{
    const long cells = (long)g->w * g->h;
    r->label = malloc(sizeof *r->label * (size_t)cells);
    int32_t *queue = malloc(sizeof *queue * (size_t)cells);
    r->size = NULL;
    r->n = 0;
    if (!r->label || !queue) {
        free(queue);
        return -1;
    }
    for (long k = 0; k < cells; k++)
        r->label[k] = nspp_grid_cell_blocked(g, (int32_t)(k % g->w), (int32_t)(k / g->w)) ? -1 : -2;
    int cap = 0;
    for (long k = 0; k < cells; k++) {
        if (r->label[k] != -2)
            continue;
        if (r->n == cap) {
            cap = cap ? 2 * cap : 16;
            long *s = realloc(r->size, sizeof *s * (size_t)cap);
            if (!s) {
                free(queue);
                return -1;
            }
            r->size = s;
        }
        const int id = r->n++;
        long head = 0, tail = 0;
        queue[tail++] = (int32_t)k;
        r->label[k] = id;
        while (head < tail) {
            const int32_t c = queue[head++];
            const int32_t cx = c % g->w, cy = c / g->w;
            const int32_t nb[4][2] = {{cx - 1, cy}, {cx + 1, cy}, {cx, cy - 1}, {cx, cy + 1}};
            for (int d = 0; d < 4; d++) {
                if (nb[d][0] < 0 || nb[d][1] < 0 || nb[d][0] >= g->w || nb[d][1] >= g->h)
                    continue;
                const int32_t q = nb[d][1] * g->w + nb[d][0];
                if (r->label[q] == -2) {
                    r->label[q] = id;
                    queue[tail++] = q;
                }
            }
        }
        r->size[id] = tail;
    }
    free(queue);
    return 0;
}

/* Region of point q: its own cell, or (the point may sit in the grid's half-cell-diagonal
 * slack) the free cell nearest to it within a few cells. -1: no free cell near. */
static int region_of(const nspp_grid *g, const regions *r, nspp_vec q)
{
    const nspp_point p = {(int32_t)lrintf(q.x), (int32_t)lrintf(q.y)};
    int32_t cx, cy;
    nspp_grid_cell_of(g, p, &cx, &cy);
    const int reach = 3;
    int best = -1;
    float best_d = 0.0f;
    for (int32_t y = cy - reach; y <= cy + reach; y++)
        for (int32_t x = cx - reach; x <= cx + reach; x++) {
            if (x < 0 || y < 0 || x >= g->w || y >= g->h || r->label[(long)y * g->w + x] < 0)
                continue;
            const nspp_vec c = nspp_grid_cell_centre(g, x, y);
            const float d = hypotf(c.x - q.x, c.y - q.y);
            if (best < 0 || d < best_d) {
                best = r->label[(long)y * g->w + x];
                best_d = d;
            }
        }
    return best;
}

static long size_of(const regions *r, int id) { return id < 0 ? 0 : r->size[id]; }

static double percent(const regions *r, int id)
{
    long total = 0;
    for (int k = 0; k < r->n; k++)
        total += r->size[k];
    return total > 0 ? 100.0 * (double)size_of(r, id) / (double)total : 0.0;
}

int tb_reach_check(const tb_scenario *sc, char *err, size_t err_len, tb_reach_cut *cut)
{
    if (cut)
        *cut = TB_REACH_OK;
    nspp_polygon polys[NSPP_MAX_OBSTACLES];
    if (sc->n_obstacles > NSPP_MAX_OBSTACLES)
        return 0; /* the loader reports it */
    for (int k = 0; k < sc->n_obstacles; k++) {
        polys[k].v = sc->obstacles[k].v;
        polys[k].n = sc->obstacles[k].n;
    }
    nspp_map map;
    map.bounds = (nspp_rect){0, 0, sc->width_px, sc->height_px};
    map.shape = sc->circle ? NSPP_WORLD_CIRCLE : NSPP_WORLD_RECT;
    map.obstacles = polys;
    map.n_obstacles = sc->n_obstacles;

    nspp_planner *pl = malloc(sizeof *pl);
    nspp_path *path = malloc(sizeof *path);
    int rc = 0;
    regions rg = {NULL, NULL, 0};
    if (!pl || !path)
        goto out; /* cannot decide: the run will tell */
    float planned_radius = -1.0f;
    int planner_ok = 0;
    int have_regions = 0;
    /* Robots of the same radius share a planner: visit radii in file order. */
    for (int first = 0; first < sc->n_robots && !rc; first++) {
        int seen = 0;
        for (int j = 0; j < first; j++)
            seen |= sc->robots[j].radius_px == sc->robots[first].radius_px;
        if (seen)
            continue;
        const float radius = sc->robots[first].radius_px;
        nspp_planner_def pd = nspp_planner_def_default();
        pd.radius_px = radius;
        pd.margin_px = sc->nspp.margin_px;
        pd.cell_px = sc->nspp.cell_px;
        if (sc->nspp.set.edge_spacing)
            pd.edge_spacing_px = sc->nspp.edge_spacing_px;
        if (sc->nspp.set.boundary_spacing)
            pd.boundary_spacing_px = sc->nspp.boundary_spacing_px;
        if (sc->nspp.set.site_offset)
            pd.site_offset_px = sc->nspp.site_offset_px;
        planner_ok = nspp_planner_init(pl, &pd, &map) == NSPP_OK;
        planned_radius = radius;
        free(rg.label);
        free(rg.size);
        rg.label = NULL;
        rg.size = NULL;
        have_regions = 0;
        if (!planner_ok)
            continue; /* the fleet's own init reports it */
        for (int i = first; i < sc->n_robots && !rc; i++) {
            const tb_robot_spec *r = &sc->robots[i];
            if (r->radius_px != planned_radius)
                continue;
            const nspp_view view = {NULL, 0, NULL};
            const nspp_point s = {(int32_t)lrintf(r->start.x), (int32_t)lrintf(r->start.y)};
            const nspp_point g = {(int32_t)lrintf(r->goal.x), (int32_t)lrintf(r->goal.y)};
            if (nspp_planner_plan(pl, &view, s, g, path) != NSPP_ERR_NO_PATH)
                continue; /* a path, or a status the run reports (capacity) */
            if (!have_regions) {
                if (label_regions(nspp_planner_grid(pl), &rg) != 0)
                    goto out;
                have_regions = 1;
            }
            const nspp_grid *grid = nspp_planner_grid(pl);
            const int a = region_of(grid, &rg, r->start), b = region_of(grid, &rg, r->goal);
            if (a >= 0 && a == b)
                continue; /* connected cells: the planner's miss, not a cut map */
            const float gap = 2.0f * pl->grid_clear_px; /* the grid closes passages narrower than this */
            tb_reach_cut c = TB_REACH_LEG;
            const double sa = (double)size_of(&rg, a), sb = (double)size_of(&rg, b);
            if (sa < TB_REACH_POCKET_RATIO * sb)
                c = TB_REACH_START;
            else if (sb < TB_REACH_POCKET_RATIO * sa)
                c = TB_REACH_GOAL;
            if (cut)
                *cut = c;
            if (c == TB_REACH_LEG)
                snprintf(err, err_len,
                         "%s: $.robots[%d]: robot %d: leg cut off: the static map separates start [%g, %g] from "
                         "goal [%g, %g] (free regions of %.0f%% and %.0f%% of the floor; no path for radius %g px "
                         "+ margin %g px, even alone)",
                         sc->file, i, r->priority, r->start.x, r->start.y, r->goal.x, r->goal.y, percent(&rg, a),
                         percent(&rg, b), r->radius_px, sc->nspp.margin_px);
            else {
                const int st = c == TB_REACH_START;
                snprintf(err, err_len,
                         "%s: $.robots[%d].%s: robot %d: %s [%g, %g] cut off: it lies in a closed region (%.0f%% of "
                         "the floor: a room, or behind a gap narrower than about %.0f px) with no path to its %s (%.0f%%) "
                         "for radius %g px + margin %g px, even alone",
                         sc->file, i, st ? "start" : "goal", r->priority, st ? "start" : "goal",
                         st ? r->start.x : r->goal.x, st ? r->start.y : r->goal.y, percent(&rg, st ? a : b),
                         (double)gap, st ? "goal" : "start", percent(&rg, st ? b : a), r->radius_px,
                         sc->nspp.margin_px);
            }
            rc = 2;
        }
    }
out:
    free(rg.label);
    free(rg.size);
    free(pl);
    free(path);
    return rc;
}
