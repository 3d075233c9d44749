/* nspp_voronoi_build: the input checked, the phases in order (see voronoi/internal.h for
 * the file map and docs/voronoi-internals.md for the design). The phases' sources are
 * part of this translation unit, so the calls between them are static calls the compiler
 * can inline, as in one file. */
#include "voronoi/internal.h"

#include "voronoi/sort.c"
#include "voronoi/sweep.c"
#include "voronoi/events.c"
#include "voronoi/clip.c"
#include "voronoi/cells.c"

#if NSPP_VORONOI_CHECKS
int nspp_voronoi_test_whole_rows;
#endif

nspp_status nspp_voronoi_build(nspp_voronoi *vd, const nspp_point *sites, int n, nspp_rect bounds)
{
    NSPP_ASSERT(vd != NULL);
    NSPP_ASSERT(sites != NULL || n == 0);
    if (n < 0 || bounds.x0 >= bounds.x1 || bounds.y0 >= bounds.y1)
        return NSPP_ERR_INVALID;
    if (n > NSPP_MAX_SITES)
        return NSPP_ERR_CAPACITY;
    if (bounds.x0 < -NSPP_VORONOI_COORD_LIMIT || bounds.x1 > NSPP_VORONOI_COORD_LIMIT ||
        bounds.y0 < -NSPP_VORONOI_COORD_LIMIT || bounds.y1 > NSPP_VORONOI_COORD_LIMIT)
        return NSPP_ERR_RANGE;
    /* One pass: the bounds lie within the coordinate range, so only a site outside them
     * can be out of it (NSPP_ERR_RANGE before NSPP_ERR_INVALID, whatever the order). */
    int32_t xmin = 0, xmax = 0, ymin = 0, ymax = 0;
    int outside = 0;
    if (n > 0) {
        xmin = xmax = sites[0].x;
        ymin = ymax = sites[0].y;
    }
    for (int i = 0; i < n; i++) {
        const nspp_point s = sites[i];
        if (s.x < bounds.x0 || s.x > bounds.x1 || s.y < bounds.y0 || s.y > bounds.y1) {
            if (s.x < -NSPP_VORONOI_COORD_LIMIT || s.x > NSPP_VORONOI_COORD_LIMIT || s.y < -NSPP_VORONOI_COORD_LIMIT ||
                s.y > NSPP_VORONOI_COORD_LIMIT)
                return NSPP_ERR_RANGE;
            outside = 1;
        }
        xmin = s.x < xmin ? s.x : xmin;
        xmax = s.x > xmax ? s.x : xmax;
        ymin = s.y < ymin ? s.y : ymin;
        ymax = s.y > ymax ? s.y : ymax;
    }
    if (n > 0 && ((int64_t)xmax - xmin > NSPP_VORONOI_SPAN_LIMIT || (int64_t)ymax - ymin > NSPP_VORONOI_SPAN_LIMIT))
        return NSPP_ERR_RANGE;
    if (outside)
        return NSPP_ERR_INVALID;

    vd->n_sites = n;
    vd->n_duplicates = 0;
    vd->n_vertices = 0;
    vd->n_edges = 0;
    vd->n_border_edges = 0;
    vor_scratch *scr = VOR_SCRATCH(vd);
    const vidx *o = scr->u.s.order;
    nspp_vor_sort_sites(vd, n, sites, xmin, xmax, ymin, ymax);
    /* Duplicates: the first occurrence (lowest index) owns the cell. From here on a site
     * is its rank r among the distinct sites in sweep order (sweep_xy[r]; sweep_site[r]
     * is its input index): the sweep and the clipping read sites, and write vertices and
     * edges, in memory order, which keeps the accesses of a large build near each other.
     * The clipping (or, with cells, the cell lists) turns ranks back into input indices. */
    int m = 0;
    for (int i = 0; i < n; i++) {
        const int s = o[i];
        if (m > 0 && scr->sweep_xy[m - 1].x == sites[s].x && scr->sweep_xy[m - 1].y == sites[s].y) {
            vd->site_rep[s] = scr->sweep_site[m - 1];
            vd->n_duplicates++;
        } else {
            vd->site_rep[s] = (vidx)s;
            scr->sweep_site[m] = (vidx)s;
            scr->sweep_xy[m++] = sites[s];
        }
    }
    int merged = 0, small = 0;
    nspp_status st = nspp_vor_sweep(vd, m, n, xmin, xmax, ymin, ymax, bounds, &merged, &small);
    if (st != NSPP_OK)
        return st;
    if (n == 0) {
        nspp_vor_cells_none(vd);
        return NSPP_OK;
    }
    int nb = 0;
    st = nspp_vor_clip(vd, scr->sweep_xy, bounds, merged, small, &nb);
    if (st != NSPP_OK)
        return st;
    return nspp_vor_cells(vd, scr->sweep_xy, bounds, nb, n, m);
}
