/* Bit occupancy grid: rasterisation of dilated shapes and exact supercover segment
 * queries (see include/nspp/grid.h). */
#include <math.h>

#include <nspp/geom.h>
#include <nspp/grid.h>

#include "nspp_math.h"

/* ------------------------------------------------------------------ helpers */

/* floor((v - o) / c) for any int32 v, o and c >= 1, clamped to int32, in 32-bit unsigned
 * arithmetic: |v - o| < 2^32 is exact as the modular difference of the two values taken
 * in the right order, so no 64-bit division is needed. */
static int32_t floor_div_off(int32_t v, int32_t o, int32_t c)
{
    const uint32_t uc = (uint32_t)c;
    if (v >= o) {
        const uint32_t q = ((uint32_t)v - (uint32_t)o) / uc; /* v - o in [0, 2^32) */
        return q > (uint32_t)INT32_MAX ? INT32_MAX : (int32_t)q;
    }
    /* v < o: floor(-d / c) = -ceil(d / c), d = o - v in [1, 2^32); ceil(d / c) in [1, 2^32). */
    const uint32_t q = ((uint32_t)o - (uint32_t)v - 1u) / uc + 1u;
    return q > (uint32_t)INT32_MAX ? INT32_MIN : -(int32_t)q;
}

static int32_t used_words(const nspp_grid *g)
{
    return (g->w * g->h + 31) / 32;
}

static void set_cell(nspp_grid *g, nspp_layer layer, int32_t cx, int32_t cy)
{
#if NSPP_GRID_EXTERNAL
    NSPP_ASSERT(layer != NSPP_LAYER_STATIC || g->ext == NULL); /* a view's static layer is read-only */
#endif
    const uint32_t idx = (uint32_t)(cy * g->w + cx);
    g->layer[layer][idx >> 5] |= 1u << (idx & 31u);
}

/* The static layer's words: the grid's own, or a compiled floor's (nspp_grid_view). */
#if NSPP_GRID_EXTERNAL
static const uint32_t *static_words(const nspp_grid *g)
{
    return g->ext != NULL ? g->ext : g->layer[0];
}
#else
#define static_words(g) ((const uint32_t *)(g)->layer[0])
#endif

static bool blocked_idx(const nspp_grid *g, int32_t idx)
{
    const uint32_t u = (uint32_t)idx;
#if NSPP_GRID_LAYERS > 1
    return (((static_words(g)[u >> 5] | g->layer[1][u >> 5]) >> (u & 31u)) & 1u) != 0;
#else
    return ((static_words(g)[u >> 5] >> (u & 31u)) & 1u) != 0;
#endif
}

/* Twice the x of cell cx's centre relative to px: 2 * (x0 + (cx + 1/2) c - px), exact in
 * int64 (|x0 - px| < 2^32, |2 cx + 1| < 2^32, c <= 2^30); the halving happens in float
 * (exact while the value stays below 2^24). The conversion is nspp_math_i64f (one int32
 * conversion when the value fits, as on every map of the paper). */
static float centre_rel(int32_t o, int32_t c, int32_t cx, int32_t px)
{
    const int64_t twice = 2 * ((int64_t)o - px) + (2 * (int64_t)cx + 1) * c;
    return 0.5f * nspp_math_i64f(twice);
}

static float centre_rel_x(const nspp_grid *g, int32_t cx, int32_t px)
{
    return centre_rel(g->world.x0, g->cell_px, cx, px);
}

static float centre_rel_y(const nspp_grid *g, int32_t cy, int32_t py)
{
    return centre_rel(g->world.y0, g->cell_px, cy, py);
}

/* Cell range [*lo, *hi] whose centres can lie in [vmin, vmax] (world px, float) along
 * one axis with origin o, clamped to [0, n - 1]. Widened by one cell against rounding:
 * the per-cell test decides. False when the range is empty. */
static bool cell_span(float vmin, float vmax, int32_t o, int32_t c, int32_t n, int32_t *lo, int32_t *hi)
{
    const float a = (vmin - (float)o) / (float)c - 0.5f;
    const float b = (vmax - (float)o) / (float)c - 0.5f;
    /* lo = floor(a) - 1, hi = ceil(b) + 1, clamped; written with the comparisons first so
     * only bounded values are converted (NaN fails them). */
    if (!(b > -2.0f) || !(a < (float)n + 1.0f))
        return false;
    *lo = a < 1.0f ? 0 : nspp_floori(a) - 1;
    *hi = b > (float)n - 2.0f ? n - 1 : nspp_ceili(b) + 1;
    return *lo <= *hi;
}

static bool finite_nonneg(float r)
{
    return isfinite(r) && r >= 0.0f;
}

/* ------------------------------------------------------------------ set-up */

NSPP_CONFIG_DEFINE_SYMBOL

nspp_status (nspp_grid_init)(nspp_grid *g, nspp_rect world, int32_t cell_px, size_t sizeof_grid)
{
    NSPP_CONFIG_CHECK(nspp_grid, sizeof_grid);
    NSPP_ASSERT(g != NULL);
    if (cell_px < 1 || world.x1 <= world.x0 || world.y1 <= world.y0)
        return NSPP_ERR_INVALID;
    /* x1 > x0: the modular difference is the exact width, in (0, 2^32). */
    const uint32_t wpx = (uint32_t)world.x1 - (uint32_t)world.x0, hpx = (uint32_t)world.y1 - (uint32_t)world.y0;
    /* Keeps every product in the supercover walk inside int64 (see segment_free). */
    if (world.x0 < -NSPP_GEOM_MAX_COORD || world.y0 < -NSPP_GEOM_MAX_COORD ||
        world.x1 > NSPP_GEOM_MAX_COORD || world.y1 > NSPP_GEOM_MAX_COORD ||
        wpx > (uint32_t)NSPP_GEOM_MAX_COORD || hpx > (uint32_t)NSPP_GEOM_MAX_COORD || cell_px > NSPP_GEOM_MAX_COORD)
        return NSPP_ERR_RANGE;
    /* wpx, cell_px <= 2^30: the sums stay below 2^31; w, h in [1, 2^30]. */
    const uint32_t uc = (uint32_t)cell_px;
    const uint32_t w = (wpx + uc - 1u) / uc, h = (hpx + uc - 1u) / uc;
#if !NSPP_GRID_WIDE
    /* Only the 32-bit segment walk is built: the cells must span <= 2^14 px each way. */
    if (w > (uint32_t)NSPP_GRID_SPAN_LIMIT / uc || h > (uint32_t)NSPP_GRID_SPAN_LIMIT / uc)
        return NSPP_ERR_RANGE;
#endif
    /* w * h > MAX without forming the product (it may pass 2^32): w > MAX / h. */
    g->world = world;
    g->cell_px = cell_px;
    g->w = (int32_t)w;
    g->h = (int32_t)h;
#if NSPP_GRID_EXTERNAL
    g->ext = NULL;
#endif
    if (w > (uint32_t)NSPP_GRID_MAX_CELLS / h)
        return NSPP_ERR_CAPACITY; /* w, h tell the caller how many cells it needed */
    /* Clear all words (not just those in use) so a grid's contents are deterministic. */
    for (int32_t i = 0; i < NSPP_GRID_WORDS; i++) {
        for (int k = 0; k < NSPP_GRID_LAYERS; k++)
            g->layer[k][i] = 0u;
    }
    return NSPP_OK;
}

#if NSPP_GRID_EXTERNAL
/* The cells w x h of a grid over `world` at cell_px, with the range checks of
 * nspp_grid_init (grid.h, written out there too so that its code stays as it was in
 * builds without views); NSPP_OK or its INVALID / RANGE status. */
static nspp_status grid_shape(nspp_rect world, int32_t cell_px, uint32_t *w_out, uint32_t *h_out)
{
    if (cell_px < 1 || world.x1 <= world.x0 || world.y1 <= world.y0)
        return NSPP_ERR_INVALID;
    /* x1 > x0: the modular difference is the exact width, in (0, 2^32). */
    const uint32_t wpx = (uint32_t)world.x1 - (uint32_t)world.x0, hpx = (uint32_t)world.y1 - (uint32_t)world.y0;
    /* Keeps every product in the supercover walk inside int64 (see segment_free). */
    if (world.x0 < -NSPP_GEOM_MAX_COORD || world.y0 < -NSPP_GEOM_MAX_COORD ||
        world.x1 > NSPP_GEOM_MAX_COORD || world.y1 > NSPP_GEOM_MAX_COORD ||
        wpx > (uint32_t)NSPP_GEOM_MAX_COORD || hpx > (uint32_t)NSPP_GEOM_MAX_COORD || cell_px > NSPP_GEOM_MAX_COORD)
        return NSPP_ERR_RANGE;
    /* wpx, cell_px <= 2^30: the sums stay below 2^31; w, h in [1, 2^30]. */
    const uint32_t uc = (uint32_t)cell_px;
    const uint32_t w = (wpx + uc - 1u) / uc, h = (hpx + uc - 1u) / uc;
#if !NSPP_GRID_WIDE
    /* Only the 32-bit segment walk is built: the cells must span <= 2^14 px each way. */
    if (w > (uint32_t)NSPP_GRID_SPAN_LIMIT / uc || h > (uint32_t)NSPP_GRID_SPAN_LIMIT / uc)
        return NSPP_ERR_RANGE;
#endif
    *w_out = w;
    *h_out = h;
    return NSPP_OK;
}

nspp_status (nspp_grid_view)(nspp_grid *g, nspp_rect world, int32_t cell_px, const uint32_t *words, int32_t n_words,
                             size_t sizeof_grid)
{
    NSPP_CONFIG_CHECK(nspp_grid, sizeof_grid);
    NSPP_ASSERT(g != NULL && words != NULL);
    /* The checks of nspp_grid_init without its capacity: the static layer is not ours. */
    uint32_t w = 0, h = 0;
    const nspp_status st = grid_shape(world, cell_px, &w, &h);
    if (st != NSPP_OK)
        return st;
    const int64_t cells = (int64_t)w * h;
    if (n_words < 0 || (int64_t)n_words * 32 < cells)
        return NSPP_ERR_INVALID;
    g->world = world;
    g->cell_px = cell_px;
    g->w = (int32_t)w;
    g->h = (int32_t)h;
    g->ext = NULL;
    if (NSPP_GRID_LAYERS > 1 && cells > NSPP_GRID_MAX_CELLS)
        return NSPP_ERR_CAPACITY; /* the dynamic layer is still the grid's own; w, h say what it needed */
    g->ext = words;
    for (int k = 1; k < NSPP_GRID_LAYERS; k++) {
        for (int32_t i = 0; i < NSPP_GRID_WORDS; i++)
            g->layer[k][i] = 0u;
    }
    return NSPP_OK;
}

const uint32_t *nspp_grid_static_words(const nspp_grid *g, int32_t *n_words)
{
    NSPP_ASSERT(g != NULL);
    if (n_words != NULL)
        *n_words = used_words(g);
    return static_words(g);
}
#endif

void nspp_grid_clear(nspp_grid *g, nspp_layer layer)
{
    NSPP_ASSERT(g != NULL && (layer == NSPP_LAYER_STATIC || layer == NSPP_LAYER_DYNAMIC));
    if ((int)layer >= NSPP_GRID_LAYERS)
        return; /* no dynamic layer in this build: nothing to clear */
#if NSPP_GRID_EXTERNAL
    if (layer == NSPP_LAYER_STATIC && g->ext != NULL)
        return; /* a view's static layer is read-only */
#endif
    const int32_t n = used_words(g);
    for (int32_t i = 0; i < n; i++)
        g->layer[layer][i] = 0u;
}

/* ------------------------------------------------------------------ rasterisation */

/* Is the centre of cell (cx, cy) inside the polygon or within sqrt(r2) of an edge?
 * Vertices are taken relative to the centre (exact integers or halves converted to
 * float), so the usual map sizes decide every case without rounding; a centre on the
 * boundary has distance 0 and is always blocked. */
static bool centre_hits_polygon(const nspp_point *poly, int n, const nspp_grid *g, int32_t cx, int32_t cy,
                                float r2)
{
    bool inside = false;
    const nspp_point *pa = &poly[n - 1];
    float ax = -centre_rel_x(g, cx, pa->x), ay = -centre_rel_y(g, cy, pa->y);
    for (int i = 0; i < n; i++) {
        const nspp_point *pb = &poly[i];
        const float bx = -centre_rel_x(g, cx, pb->x), by = -centre_rel_y(g, cy, pb->y);
        const float ux = nspp_math_i64f((int64_t)pb->x - pa->x), uy = nspp_math_i64f((int64_t)pb->y - pa->y);
        const float len2 = ux * ux + uy * uy;
        const float tnum = -(ax * ux + ay * uy); /* (centre - a) . u */
        const float cross = uy * ax - ux * ay;   /* u x (centre - a) */
        if (tnum <= 0.0f) {
            /* Nearest point of the edge is a. */
            if (ax * ax + ay * ay <= r2)
                return true;
        } else if (tnum >= len2) {
            /* Nearest point is b. */
            if (bx * bx + by * by <= r2)
                return true;
        } else if (cross * cross <= r2 * len2) {
            /* Perpendicular foot inside the edge: d^2 = cross^2 / len2. */
            return true;
        }
        /* Crossing parity of the +x ray from the centre (half-open rule on y). */
        if ((ay > 0.0f) != (by > 0.0f)) {
            if ((by > ay) ? (cross > 0.0f) : (cross < 0.0f))
                inside = !inside;
        }
        pa = pb;
        ax = bx;
        ay = by;
    }
    return inside;
}

nspp_status nspp_grid_add_polygon(nspp_grid *g, nspp_layer layer, const nspp_point *poly, int n, float radius)
{
    NSPP_ASSERT(g != NULL && (poly != NULL || n <= 0));
    NSPP_ASSERT(layer == NSPP_LAYER_STATIC || layer == NSPP_LAYER_DYNAMIC);
    if ((int)layer >= NSPP_GRID_LAYERS)
        return NSPP_ERR_CAPACITY;
    const nspp_status st = nspp_geom_polygon_validate(poly, n);
    if (st != NSPP_OK)
        return st;
    if (!finite_nonneg(radius))
        return NSPP_ERR_INVALID;
    int32_t minx = poly[0].x, maxx = poly[0].x, miny = poly[0].y, maxy = poly[0].y;
    for (int i = 1; i < n; i++) {
        minx = poly[i].x < minx ? poly[i].x : minx;
        maxx = poly[i].x > maxx ? poly[i].x : maxx;
        miny = poly[i].y < miny ? poly[i].y : miny;
        maxy = poly[i].y > maxy ? poly[i].y : maxy;
    }
    int32_t i0, i1, j0, j1;
    if (!cell_span((float)minx - radius, (float)maxx + radius, g->world.x0, g->cell_px, g->w, &i0, &i1) ||
        !cell_span((float)miny - radius, (float)maxy + radius, g->world.y0, g->cell_px, g->h, &j0, &j1))
        return NSPP_OK;
    const float r2 = radius * radius;
    for (int32_t cy = j0; cy <= j1; cy++)
        for (int32_t cx = i0; cx <= i1; cx++)
            if (centre_hits_polygon(poly, n, g, cx, cy, r2))
                set_cell(g, layer, cx, cy);
    return NSPP_OK;
}

nspp_status nspp_grid_add_disk(nspp_grid *g, nspp_layer layer, nspp_vec c, float radius)
{
    NSPP_ASSERT(g != NULL && (layer == NSPP_LAYER_STATIC || layer == NSPP_LAYER_DYNAMIC));
    if ((int)layer >= NSPP_GRID_LAYERS)
        return NSPP_ERR_CAPACITY;
    if (!finite_nonneg(radius) || !isfinite(c.x) || !isfinite(c.y))
        return NSPP_ERR_INVALID;
    int32_t i0, i1, j0, j1;
    if (!cell_span(c.x - radius, c.x + radius, g->world.x0, g->cell_px, g->w, &i0, &i1) ||
        !cell_span(c.y - radius, c.y + radius, g->world.y0, g->cell_px, g->h, &j0, &j1))
        return NSPP_OK;
    const float r2 = radius * radius;
    for (int32_t cy = j0; cy <= j1; cy++) {
        const float dy = centre_rel_y(g, cy, 0) - c.y;
        for (int32_t cx = i0; cx <= i1; cx++) {
            const float dx = centre_rel_x(g, cx, 0) - c.x;
            if (dx * dx + dy * dy <= r2)
                set_cell(g, layer, cx, cy);
        }
    }
    return NSPP_OK;
}

nspp_status nspp_grid_add_boundary_rect(nspp_grid *g, nspp_layer layer, nspp_rect rect, float radius)
{
    NSPP_ASSERT(g != NULL && (layer == NSPP_LAYER_STATIC || layer == NSPP_LAYER_DYNAMIC));
    if ((int)layer >= NSPP_GRID_LAYERS)
        return NSPP_ERR_CAPACITY;
    if (!finite_nonneg(radius) || rect.x1 <= rect.x0 || rect.y1 <= rect.y0)
        return NSPP_ERR_INVALID;
    /* The free cells form a box of columns [fi0, fi1] x rows [fj0, fj1]: a centre is free
     * when it is farther than `radius` from every side. Columns and rows are independent. */
    int32_t fi0 = g->w, fi1 = -1, fj0 = g->h, fj1 = -1;
    for (int32_t cx = 0; cx < g->w; cx++) {
        if (centre_rel_x(g, cx, rect.x0) > radius && -centre_rel_x(g, cx, rect.x1) > radius) {
            fi0 = cx < fi0 ? cx : fi0;
            fi1 = cx;
        }
    }
    for (int32_t cy = 0; cy < g->h; cy++) {
        if (centre_rel_y(g, cy, rect.y0) > radius && -centre_rel_y(g, cy, rect.y1) > radius) {
            fj0 = cy < fj0 ? cy : fj0;
            fj1 = cy;
        }
    }
    for (int32_t cy = 0; cy < g->h; cy++) {
        const bool row_free = cy >= fj0 && cy <= fj1;
        for (int32_t cx = 0; cx < g->w; cx++)
            if (!row_free || cx < fi0 || cx > fi1)
                set_cell(g, layer, cx, cy);
    }
    return NSPP_OK;
}

nspp_status nspp_grid_add_boundary_circle(nspp_grid *g, nspp_layer layer, nspp_vec c, float R, float radius)
{
    NSPP_ASSERT(g != NULL && (layer == NSPP_LAYER_STATIC || layer == NSPP_LAYER_DYNAMIC));
    if ((int)layer >= NSPP_GRID_LAYERS)
        return NSPP_ERR_CAPACITY;
    if (!isfinite(R) || !(R > 0.0f) || !finite_nonneg(radius) || !isfinite(c.x) || !isfinite(c.y))
        return NSPP_ERR_INVALID;
    /* Free: strictly closer than R - radius to the centre. */
    const float lim = R - radius;
    const float lim2 = lim > 0.0f ? lim * lim : 0.0f;
    for (int32_t cy = 0; cy < g->h; cy++) {
        const float dy = centre_rel_y(g, cy, 0) - c.y;
        for (int32_t cx = 0; cx < g->w; cx++) {
            const float dx = centre_rel_x(g, cx, 0) - c.x;
            if (lim <= 0.0f || dx * dx + dy * dy >= lim2)
                set_cell(g, layer, cx, cy);
        }
    }
    return NSPP_OK;
}

/* ------------------------------------------------------------------ queries */

bool nspp_grid_cell_blocked(const nspp_grid *g, int32_t cx, int32_t cy)
{
    NSPP_ASSERT(g != NULL);
    if (cx < 0 || cy < 0 || cx >= g->w || cy >= g->h)
        return true;
    return blocked_idx(g, cy * g->w + cx);
}

void nspp_grid_cell_of(const nspp_grid *g, nspp_point p, int32_t *cx, int32_t *cy)
{
    NSPP_ASSERT(g != NULL && cx != NULL && cy != NULL);
    *cx = floor_div_off(p.x, g->world.x0, g->cell_px);
    *cy = floor_div_off(p.y, g->world.y0, g->cell_px);
}

nspp_vec nspp_grid_cell_centre(const nspp_grid *g, int32_t cx, int32_t cy)
{
    NSPP_ASSERT(g != NULL);
    nspp_vec v = {centre_rel_x(g, cx, 0), centre_rel_y(g, cy, 0)};
    return v;
}

bool nspp_grid_point_free(const nspp_grid *g, nspp_point p)
{
    NSPP_ASSERT(g != NULL);
#if NSPP_GRID_WIDE
    if (g->w > NSPP_GRID_SPAN_LIMIT / g->cell_px || g->h > NSPP_GRID_SPAN_LIMIT / g->cell_px) {
        int32_t cx, cy;
        nspp_grid_cell_of(g, p, &cx, &cy);
        return !nspp_grid_cell_blocked(g, cx, cy);
    }
#endif
    /* Spans <= 2^14 px: p - origin as uint32 is the true offset when that is >= 0 and at
     * least 2^30 when it is negative (origin within +-2^30), a cell beyond the grid either
     * way: one unsigned division and bound test per axis (as in segment_free). */
    const uint32_t c = (uint32_t)g->cell_px;
    const uint32_t cx = ((uint32_t)p.x - (uint32_t)g->world.x0) / c, cy = ((uint32_t)p.y - (uint32_t)g->world.y0) / c;
    if (cx >= (uint32_t)g->w || cy >= (uint32_t)g->h)
        return false;
    return !blocked_idx(g, (int32_t)(cy * (uint32_t)g->w + cx));
}

/* The supercover walk, 32-bit (the grid spans at most NSPP_GRID_SPAN_LIMIT = 2^14 px each
 * way). xa, ya, xb, yb: the endpoints relative to the grid origin, already mirrored so
 * the walk runs towards +x, +y (sx, sy: the index steps in the real grid for one
 * mirrored step), all in (0, W) x (0, H). From cell (i, j) of a, with rx, ry the offsets
 * of a in it: nx, ny are the distances to the first vertical / horizontal line ahead, kx,
 * ky the number of lines each way the closed segment reaches (a line hit exactly at b
 * counts), and the crossing times nx / dx, ny / dy are compared exactly as nx dy vs ny dx,
 * kept as one difference `diff` (x line first when < 0, y line first when > 0, both at a
 * cell corner when 0). Every product is below (dx + c) dy < 2^29.
 * No per-step test of kx or ky is needed: when dx, dy > 0, the next x line after the last
 * counted one is crossed after b (time > 1) while every remaining y line is crossed at
 * time <= 1, so the comparison itself picks y (and the other way round); an axis-parallel
 * walk starts with diff at +-2^30, which never changes (the step it would add is 0). */
static bool walk32(const nspp_grid *g, int32_t xa, int32_t ya, int32_t xb, int32_t yb, int32_t sx, int32_t sy)
{
    const int32_t c = g->cell_px;
    const int32_t dx = xb - xa, dy = yb - ya; /* both >= 0, < 2^14 */
    const int32_t i = (int32_t)((uint32_t)xa / (uint32_t)c), j = (int32_t)((uint32_t)ya / (uint32_t)c);
    const int32_t rx = xa - i * c, ry = ya - j * c;
    const int32_t oi = sx > 0 ? i : g->w - 1 - i;
    const int32_t oj = sy > 0 ? j : g->h - 1 - j;
    int32_t idx = oj * g->w + oi;
    /* Both layers' base pointers in registers for the cell tests, all inline (the dynamic
     * layer lies more than 4 KiB past the static one: no load offset reaches it). */
    const uint32_t *l0 = static_words(g);
#if NSPP_GRID_LAYERS > 1
    const uint32_t *l1 = g->layer[1];
#define CELL_BLOCKED(v) ((((l0[(uint32_t)(v) >> 5] | l1[(uint32_t)(v) >> 5]) >> ((uint32_t)(v) & 31u)) & 1u) != 0)
#else
#define CELL_BLOCKED(v) (((l0[(uint32_t)(v) >> 5] >> ((uint32_t)(v) & 31u)) & 1u) != 0)
#endif

    /* Start point on a grid line: it also touches the cells behind it (mirrored -x/-y). */
    if ((rx == 0 && CELL_BLOCKED(idx - sx)) || (ry == 0 && CELL_BLOCKED(idx - sy)) ||
        (rx == 0 && ry == 0 && CELL_BLOCKED(idx - sx - sy)) || CELL_BLOCKED(idx))
        return false;
    const int32_t nx = c - rx, ny = c - ry;
    const int32_t kx = dx >= nx ? (int32_t)((uint32_t)(dx - nx) / (uint32_t)c) + 1 : 0;
    const int32_t ky = dy >= ny ? (int32_t)((uint32_t)(dy - ny) / (uint32_t)c) + 1 : 0;
    /* A vertical (horizontal) segment lying on a grid line touches the column (row)
     * behind it along its whole length: a plain walk testing both cells of each step. */
    const int32_t twin = (dx == 0 && rx == 0) ? -sx : ((dy == 0 && ry == 0) ? -sy : 0);
    if (twin != 0) {
        const int32_t step = dx == 0 ? sy : sx;
        if (CELL_BLOCKED(idx + twin))
            return false;
        for (int32_t k = kx + ky; k > 0; k--) {
            idx += step;
            if (CELL_BLOCKED(idx) || CELL_BLOCKED(idx + twin))
                return false;
        }
        return true;
    }
    /* Walked along its major axis (1) with the minor one (2) second: transposing swaps
     * the roles of the two steps and the sign of the crossing test, not the cells touched,
     * and the step taken most often is then the first branch (2 instructions per cell
     * fewer on a steep segment). */
    int32_t s1 = sx, s2 = sy, d1 = dx, d2 = dy, n1 = nx, n2 = ny;
    if (dy > dx) {
        s1 = sy;
        s2 = sx;
        d1 = dy;
        d2 = dx;
        n1 = ny;
        n2 = nx;
    }
    const int32_t step1 = c * d2, step2 = c * d1;
    /* d1 >= d2: d2 == 0 leaves only major steps (and step1 == 0 keeps diff negative). */
    int32_t diff = d2 == 0 ? -(1 << 30) : n1 * d2 - n2 * d1;
    /* Counted down at the bottom (one subtract-and-branch per cell). A corner step takes
     * two crossings and always has two left: both lines lie at the same time, which is
     * <= 1 (a line counted in kx or ky) or the walk would have ended. */
    int32_t k = kx + ky;
    if (k > 0) {
        do {
            if (diff < 0) {
                idx += s1; /* cross a line across the major axis */
                diff += step1;
            } else if (diff > 0) {
                idx += s2; /* cross a line across the minor axis */
                diff -= step2;
            } else {
                /* Through a cell corner: all four cells around it are touched. */
#ifdef NSPP_UNIT_TESTING
                NSPP_ASSERT(k >= 2); /* proved above: checked by the tests, not per step */
#endif
                if (CELL_BLOCKED(idx + s1) || CELL_BLOCKED(idx + s2))
                    return false;
                idx += s1 + s2;
                diff += step1 - step2;
                k--;
            }
            if (CELL_BLOCKED(idx))
                return false;
        } while (--k != 0);
    }
#undef CELL_BLOCKED
    return true;
}

#if NSPP_GRID_WIDE
/* The same walk in int64_t, for grids wider or taller than NSPP_GRID_SPAN_LIMIT px: ex, ey
 * are bounded by (dx + c) dy and (dy + c) dx (< 2^62 in grid_init's range). */
static bool walk64(const nspp_grid *g, int32_t idx, int32_t sx, int32_t sy, int32_t twin, int64_t c, int64_t dx,
                   int64_t dy, int64_t rx, int64_t ry)
{
    const uint32_t uc = (uint32_t)c;
    const int64_t nx = c - rx, ny = c - ry;
    int64_t kx = dx >= nx ? (int64_t)((uint32_t)(dx - nx) / uc) + 1 : 0;
    int64_t ky = dy >= ny ? (int64_t)((uint32_t)(dy - ny) / uc) + 1 : 0;
    int64_t ex = nx * dy, ey = ny * dx;
    const int64_t stepx = c * dy, stepy = c * dx;
    if (blocked_idx(g, idx) || (twin != 0 && blocked_idx(g, idx + twin)))
        return false;
    while (kx > 0 || ky > 0) {
        if (kx > 0 && (ky == 0 || ex < ey)) {
            idx += sx; /* cross a vertical line */
            ex += stepx;
            kx--;
        } else if (ky > 0 && (kx == 0 || ey < ex)) {
            idx += sy; /* cross a horizontal line */
            ey += stepy;
            ky--;
        } else {
            /* Through a cell corner: all four cells around it are touched. */
            if (blocked_idx(g, idx + sx) || blocked_idx(g, idx + sy))
                return false;
            idx += sx + sy;
            ex += stepx;
            ey += stepy;
            kx--;
            ky--;
        }
        if (blocked_idx(g, idx) || (twin != 0 && blocked_idx(g, idx + twin)))
            return false;
    }
    return true;
}

/* A walk starting on a vertical (on_x) or horizontal (on_y) grid line also touches the
 * cell behind it, and on a grid vertex the diagonal one (steps sx, sy mirrored;
 * walk32 makes the same test on its layer pointers). */
static inline bool start_behind_blocked(const nspp_grid *g, int32_t idx, int32_t sx, int32_t sy, bool on_x, bool on_y)
{
    return (on_x && blocked_idx(g, idx - sx)) || (on_y && blocked_idx(g, idx - sy)) ||
           (on_x && on_y && blocked_idx(g, idx - sx - sy));
}

static bool segment_free_wide(const nspp_grid *g, nspp_point a, nspp_point b)
{
    const int64_t c = g->cell_px;
    const int64_t W = (int64_t)g->w * c, H = (int64_t)g->h * c;
    int64_t xa = (int64_t)a.x - g->world.x0, ya = (int64_t)a.y - g->world.y0;
    int64_t xb = (int64_t)b.x - g->world.x0, yb = (int64_t)b.y - g->world.y0;
    if (xa <= 0 || xa >= W || xb <= 0 || xb >= W || ya <= 0 || ya >= H || yb <= 0 || yb >= H)
        return false;
    int32_t sx = 1, sy = g->w;
    if (xb < xa) {
        xa = W - xa;
        xb = W - xb;
        sx = -1;
    }
    if (yb < ya) {
        ya = H - ya;
        yb = H - yb;
        sy = -g->w;
    }
    const int64_t dx = xb - xa, dy = yb - ya; /* both >= 0, < 2^31 (grid_init's range) */
    /* 0 < xa, ya < 2^31 and c < 2^31 (grid_init's range): 32-bit unsigned divisions are
     * exact floors. */
    const uint32_t uc = (uint32_t)c;
    const int64_t i = (int64_t)((uint32_t)xa / uc), j = (int64_t)((uint32_t)ya / uc);
    const int64_t rx = xa - i * c, ry = ya - j * c;
    const int32_t oi = sx > 0 ? (int32_t)i : g->w - 1 - (int32_t)i;
    const int32_t oj = sy > 0 ? (int32_t)j : g->h - 1 - (int32_t)j;
    const int32_t idx = oj * g->w + oi;
    if (start_behind_blocked(g, idx, sx, sy, rx == 0, ry == 0))
        return false;
    const int32_t twin = (dx == 0 && rx == 0) ? -sx : ((dy == 0 && ry == 0) ? -sy : 0);
    return walk64(g, idx, sx, sy, twin, c, dx, dy, rx, ry);
}
#endif

bool nspp_grid_segment_free(const nspp_grid *g, nspp_point a, nspp_point b)
{
    NSPP_ASSERT(g != NULL);
#if NSPP_GRID_WIDE
    if (g->w > NSPP_GRID_SPAN_LIMIT / g->cell_px || g->h > NSPP_GRID_SPAN_LIMIT / g->cell_px)
        return segment_free_wide(g, a, b);
#endif
    /* The grid spans W, H <= 2^14 px (grid_init) and its origin lies in
     * [-2^30, 2^30]: the modular difference p - origin (uint32) equals the true one when
     * that is in [0, 2^32), and is >= 2^30 when it is negative, so one unsigned test
     * `u - 1 < W - 1` decides 0 < p - origin < W exactly for any int32 p. */
    const uint32_t W = (uint32_t)(g->w * g->cell_px), H = (uint32_t)(g->h * g->cell_px);
    const uint32_t xa = (uint32_t)a.x - (uint32_t)g->world.x0, ya = (uint32_t)a.y - (uint32_t)g->world.y0;
    const uint32_t xb = (uint32_t)b.x - (uint32_t)g->world.x0, yb = (uint32_t)b.y - (uint32_t)g->world.y0;
    /* A closed cell outside the grid is touched unless both endpoints (hence the whole
     * segment, the grid being convex) lie strictly inside (0, W) x (0, H). */
    if (xa - 1u >= W - 1u || xb - 1u >= W - 1u || ya - 1u >= H - 1u || yb - 1u >= H - 1u)
        return false;
    /* Mirror each axis so the walk runs towards +x, +y. Closed cells map to closed cells
     * (column i <-> w-1-i), so the touched set is preserved. */
    const bool mx = xb < xa, my = yb < ya;
    return walk32(g, (int32_t)(mx ? W - xa : xa), (int32_t)(my ? H - ya : ya), (int32_t)(mx ? W - xb : xb),
                  (int32_t)(my ? H - yb : yb), mx ? -1 : 1, my ? -g->w : g->w);
}
