#include "check.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <nspp/geom.h>
#include <nspp/grid.h>

#define P(x, y) ((nspp_point){(x), (y)})
#define V(x, y) ((nspp_vec){(x), (y)})
#define R(a, b, c, d) ((nspp_rect){(a), (b), (c), (d)})
#define COUNT(a) ((int)(sizeof(a) / sizeof((a)[0])))

/* The grid is ~16 KiB: keep it off the stack. */
static nspp_grid G;

/* The layer the oracle tests draw in: the dynamic one where the build has two
 * (config.h's default), else the only one (NSPP_GRID_LAYERS 1, the firmware's
 * capacities: test_grid_fwcfg on the target). The checks that keep the two layers
 * apart run where there are two. */
#define DRAW (NSPP_GRID_LAYERS > 1 ? NSPP_LAYER_DYNAMIC : NSPP_LAYER_STATIC)

static uint64_t rng_next(uint64_t *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return *s >> 33;
}
static int32_t rng_range(uint64_t *s, int32_t lo, int32_t hi)
{
    return (int32_t)(lo + (int64_t)(rng_next(s) % (uint64_t)((int64_t)hi - lo + 1)));
}
static double rng_unit(uint64_t *s)
{
    return (double)(rng_next(s) % 1000003u) / 1000003.0;
}

/* Cell centre in double, computed independently of the library. */
static double cx_d(const nspp_grid *g, int i)
{
    return g->world.x0 + (i + 0.5) * g->cell_px;
}
static double cy_d(const nspp_grid *g, int j)
{
    return g->world.y0 + (j + 0.5) * g->cell_px;
}

/* ------------------------------------------------------------------ double oracles */

static double d_point_seg(double px, double py, double ax, double ay, double bx, double by)
{
    const double ux = bx - ax, uy = by - ay, l2 = ux * ux + uy * uy;
    double t = l2 > 0 ? ((px - ax) * ux + (py - ay) * uy) / l2 : 0.0;
    t = t < 0 ? 0 : (t > 1 ? 1 : t);
    const double dx = px - (ax + t * ux), dy = py - (ay + t * uy);
    return sqrt(dx * dx + dy * dy);
}

/* Signed distance-like oracle: returns the distance from (px, py) to the polygon region
 * (0 inside). Inside is decided by a crossing count in double (exact for these small
 * half-integer inputs). */
static double d_point_poly(double px, double py, const nspp_point *poly, int n)
{
    int inside = 0;
    double best = 1e300;
    for (int i = 0, j = n - 1; i < n; j = i++) {
        const double ax = poly[j].x, ay = poly[j].y, bx = poly[i].x, by = poly[i].y;
        const double d = d_point_seg(px, py, ax, ay, bx, by);
        if (d < best)
            best = d;
        if ((ay > py) != (by > py)) {
            const double xint = ax + (py - ay) * (bx - ax) / (by - ay);
            if (xint > px)
                inside ^= 1;
        }
    }
    return inside ? 0.0 : best;
}

typedef struct cmp_stats {
    int cells, blocked, ambiguous;
} cmp_stats;

/* Compare every cell of a layer with an oracle: v = f(centre) and the cell must be
 * blocked iff v <= 0 (v = distance - radius for obstacles). Cells with 0 < |v| < 1e-4
 * are closer to the threshold than float can resolve: they are only counted. */
typedef double (*oracle_fn)(const void *ctx, double px, double py);

static cmp_stats compare_layer(const nspp_grid *g, nspp_layer layer, oracle_fn f, const void *ctx)
{
    cmp_stats st = {0, 0, 0};
    for (int j = 0; j < g->h; j++)
        for (int i = 0; i < g->w; i++) {
            const uint32_t idx = (uint32_t)(j * g->w + i);
            const bool got = (g->layer[layer][idx >> 5] >> (idx & 31u)) & 1u;
            const double v = f(ctx, cx_d(g, i), cy_d(g, j));
            st.cells++;
            if (v != 0.0 && fabs(v) < 1e-4) {
                st.ambiguous++;
                continue;
            }
            const bool want = v <= 0.0;
            if (got != want)
                fail_msg("cell (%d,%d) centre (%.2f,%.2f): grid %d oracle %d (dist-r=%g)", i, j, cx_d(g, i),
                         cy_d(g, j), got, want, v);
            st.blocked += want;
        }
    return st;
}

typedef struct poly_ctx {
    const nspp_point *poly;
    int n;
    double r;
} poly_ctx;

static double oracle_poly(const void *ctx, double px, double py)
{
    const poly_ctx *c = ctx;
    return d_point_poly(px, py, c->poly, c->n) - c->r;
}

/* ------------------------------------------------------------------ init and capacity */

static void test_grid_init_statuses(void **state)
{
    (void)state;
    assert_int_equal(nspp_grid_init(&G, R(0, 0, 880, 880), 4), NSPP_OK);
    assert_int_equal(G.w, 220);
    assert_int_equal(G.h, 220);
    assert_int_equal(nspp_grid_init(&G, R(0, 0, 881, 875), 4), NSPP_OK);
    assert_int_equal(G.w, 221); /* last column and row stick out */
    assert_int_equal(G.h, 219);
    assert_int_equal(nspp_grid_init(&G, R(0, 0, 880, 880), 0), NSPP_ERR_INVALID);
    assert_int_equal(nspp_grid_init(&G, R(0, 0, 880, 880), -4), NSPP_ERR_INVALID);
    assert_int_equal(nspp_grid_init(&G, R(10, 0, 10, 880), 4), NSPP_ERR_INVALID);
    assert_int_equal(nspp_grid_init(&G, R(0, 5, 880, 4), 4), NSPP_ERR_INVALID);
    const int32_t M = (int32_t)NSPP_GEOM_MAX_COORD;
    assert_int_equal(nspp_grid_init(&G, R(-M - 1, 0, 0, 10), 1 << 26), NSPP_ERR_RANGE);
    assert_int_equal(nspp_grid_init(&G, R(-M, 0, M, 10), 1 << 26), NSPP_ERR_RANGE); /* 2^31 wide */
    assert_int_equal(nspp_grid_init(&G, R(0, 0, 10, 10), M + 1), NSPP_ERR_RANGE);
    /* 128 x 128 cells of 2^23 px (past NSPP_GRID_SPAN_LIMIT: the narrow build's range). */
    assert_int_equal(nspp_grid_init(&G, R(-M, -M, 0, 0), 1 << 23), NSPP_GRID_WIDE ? NSPP_OK : NSPP_ERR_RANGE);
    assert_int_equal(nspp_grid_init(&G, R(0, 0, 512, 512), 4), NSPP_OK);
    assert_int_equal(G.w, 128);
    /* A failed init leaves the grid as it was. */
    assert_int_equal(nspp_grid_init(&G, R(0, 0, 880, 880), 0), NSPP_ERR_INVALID);
    assert_int_equal(G.w, 128);
}

static void test_grid_capacity_exact_and_one_over(void **state)
{
    (void)state;
    /* NSPP_GRID_MAX_CELLS as a rectangle of cells: MAX/hc x hc, hc the largest divisor
     * up to 256 (65 536 = 256 x 256; the firmware's 48 416 = 272 x 178). */
    int32_t hc = 256;
    while (NSPP_GRID_MAX_CELLS % hc != 0)
        hc--;
    const int32_t wc = NSPP_GRID_MAX_CELLS / hc;
    assert_int_equal(nspp_grid_init(&G, R(0, 0, wc * 4, hc * 4), 4), NSPP_OK);
    assert_int_equal(G.w * G.h, NSPP_GRID_MAX_CELLS);
    /* The very last cell is usable and distinct from its neighbours. */
    assert_int_equal(nspp_grid_add_disk(&G, DRAW, nspp_grid_cell_centre(&G, wc - 1, hc - 1), 0.0f),
                     NSPP_OK);
    assert_true(nspp_grid_cell_blocked(&G, wc - 1, hc - 1));
    assert_false(nspp_grid_cell_blocked(&G, wc - 2, hc - 1));
    assert_false(nspp_grid_cell_blocked(&G, wc - 1, hc - 2));
    assert_true(nspp_grid_cell_blocked(&G, wc, hc - 1)); /* outside */
    assert_true(nspp_grid_cell_blocked(&G, wc - 1, hc));
    /* One more pixel makes one more row or column of cells: over capacity. */
    assert_int_equal(nspp_grid_init(&G, R(0, 0, wc * 4 + 1, hc * 4), 4), NSPP_ERR_CAPACITY);
    assert_int_equal(nspp_grid_init(&G, R(0, 0, wc * 4, hc * 4 + 1), 4), NSPP_ERR_CAPACITY);
    /* Exactly MAX and MAX + 1 cells with a 1-px cell (a single line of cells; wider than
     * NSPP_GRID_SPAN_LIMIT, so the narrow build says NSPP_ERR_RANGE to both). */
    const bool narrow = !NSPP_GRID_WIDE && NSPP_GRID_MAX_CELLS > NSPP_GRID_SPAN_LIMIT;
    assert_int_equal(nspp_grid_init(&G, R(0, 0, NSPP_GRID_MAX_CELLS, 1), 1), narrow ? NSPP_ERR_RANGE : NSPP_OK);
    assert_int_equal(nspp_grid_init(&G, R(0, 0, NSPP_GRID_MAX_CELLS + 1, 1), 1),
                     narrow ? NSPP_ERR_RANGE : NSPP_ERR_CAPACITY);
    /* Huge but cell-coarse worlds fit; the product is computed without overflow. */
    assert_int_equal(nspp_grid_init(&G, R(0, 0, 1 << 30, 1 << 30), 1), NSPP_GRID_WIDE ? NSPP_ERR_CAPACITY : NSPP_ERR_RANGE);
}

static void test_grid_null_asserts(void **state)
{
    (void)state;
    expect_assert_failure(nspp_grid_init(NULL, R(0, 0, 10, 10), 1));
    expect_assert_failure(nspp_grid_segment_free(NULL, P(1, 1), P(2, 2)));
}

static void test_grid_cell_of_and_centre(void **state)
{
    (void)state;
    assert_int_equal(nspp_grid_init(&G, R(-10, 7, 90, 107), 5), NSPP_OK);
    int32_t cx, cy;
    nspp_grid_cell_of(&G, P(-10, 7), &cx, &cy);
    assert_int_equal(cx, 0);
    assert_int_equal(cy, 0);
    nspp_grid_cell_of(&G, P(-6, 11), &cx, &cy);
    assert_int_equal(cx, 0);
    assert_int_equal(cy, 0);
    nspp_grid_cell_of(&G, P(-5, 12), &cx, &cy);
    assert_int_equal(cx, 1);
    assert_int_equal(cy, 1);
    nspp_grid_cell_of(&G, P(-11, 6), &cx, &cy); /* floor, not truncation */
    assert_int_equal(cx, -1);
    assert_int_equal(cy, -1);
    nspp_grid_cell_of(&G, P(-16, 1), &cx, &cy);
    assert_int_equal(cx, -2);
    assert_int_equal(cy, -2);
    const nspp_vec c = nspp_grid_cell_centre(&G, 3, 2);
    assert_float_equal(c.x, -10.0f + 17.5f, 0.0f);
    assert_float_equal(c.y, 7.0f + 12.5f, 0.0f);
}

static void test_grid_point_free_and_layers(void **state)
{
    (void)state;
    assert_int_equal(nspp_grid_init(&G, R(0, 0, 40, 40), 4), NSPP_OK);
    assert_true(nspp_grid_point_free(&G, P(0, 0)));
    assert_true(nspp_grid_point_free(&G, P(39, 39)));
    assert_false(nspp_grid_point_free(&G, P(40, 20))); /* x1 is outside the cells */
    assert_false(nspp_grid_point_free(&G, P(-1, 20)));
    assert_false(nspp_grid_point_free(&G, P(20, -1)));
    assert_int_equal(nspp_grid_add_disk(&G, NSPP_LAYER_STATIC, V(10, 10), 0.0f), NSPP_OK); /* cell (2,2) */
#if NSPP_GRID_LAYERS > 1
    assert_int_equal(nspp_grid_add_disk(&G, NSPP_LAYER_DYNAMIC, V(30, 30), 0.0f), NSPP_OK); /* cell (7,7) */
#endif
    assert_false(nspp_grid_point_free(&G, P(8, 8)));
    assert_false(nspp_grid_point_free(&G, P(11, 11)));
    assert_true(nspp_grid_point_free(&G, P(12, 11)));
#if NSPP_GRID_LAYERS > 1
    assert_false(nspp_grid_point_free(&G, P(28, 31)));
#endif
    nspp_grid_clear(&G, NSPP_LAYER_DYNAMIC);
    assert_true(nspp_grid_point_free(&G, P(28, 31)));
    assert_false(nspp_grid_point_free(&G, P(8, 8)));
    nspp_grid_clear(&G, NSPP_LAYER_STATIC);
    assert_true(nspp_grid_point_free(&G, P(8, 8)));
}

/* point_free agrees with cell_of + cell_blocked everywhere: grids at the origin limits
 * (+-2^30), points anywhere in int32 (its unsigned shortcut wraps negative offsets). */
static void test_grid_point_free_matches_cell_of(void **state)
{
    (void)state;
    uint64_t r = 0x5eedu;
    const int32_t lim = NSPP_GEOM_MAX_COORD;
    const nspp_rect worlds[4] = {R(0, 0, 880, 880), R(-lim, -lim, -lim + 1000, -lim + 700), R(lim - 999, lim - 640, lim, lim),
                                 R(-37, 11, 400, 333)};
    for (int w = 0; w < 4; w++) {
        assert_int_equal(nspp_grid_init(&G, worlds[w], 4 + w), NSPP_OK);
        for (int k = 0; k < 200; k++) /* some blocked cells */
            (void)nspp_grid_add_disk(&G, NSPP_LAYER_STATIC,
                                     V((float)rng_range(&r, worlds[w].x0, worlds[w].x1), (float)rng_range(&r, worlds[w].y0, worlds[w].y1)),
                                     2.0f);
        for (int k = 0; k < 20000; k++) {
            nspp_point p;
            if (k % 4 == 0)
                p = P(rng_range(&r, INT32_MIN, INT32_MAX), rng_range(&r, INT32_MIN, INT32_MAX));
            else
                p = P(rng_range(&r, worlds[w].x0 - 50, worlds[w].x1 + 50), rng_range(&r, worlds[w].y0 - 50, worlds[w].y1 + 50));
            int32_t cx, cy;
            nspp_grid_cell_of(&G, p, &cx, &cy);
            assert_int_equal(nspp_grid_point_free(&G, p), !nspp_grid_cell_blocked(&G, cx, cy));
        }
    }
}

/* ------------------------------------------------------------------ rasterisation */

static const nspp_point L_SHAPE[] = {{100, 100}, {220, 100}, {220, 140}, {140, 140}, {140, 260}, {100, 260}};
static const nspp_point U_SHAPE[] = {{300, 100}, {420, 100}, {420, 240}, {390, 240},
                                     {390, 140}, {330, 140}, {330, 240}, {300, 240}};
static const nspp_point STAR[] = {{150, 300}, {168, 352}, {223, 355}, {179, 388}, {195, 441},
                                  {150, 410}, {105, 441}, {121, 388}, {77, 355}, {132, 352}};
static const nspp_point SLIVER[] = {{310, 320}, {460, 333}, {311, 339}}; /* thin, slanted */

/* Words of a layer in use by the current grid (later words may hold older data). */
static int used_words(const nspp_grid *g)
{
    return (g->w * g->h + 31) / 32;
}

static void check_polygon(const nspp_point *poly, int n, int32_t cell, nspp_rect world, int *total_blocked)
{
    const float radii[] = {0.0f, 3.0f, 8.5f, 20.0f, 22.83f};
    /* On the target (emulated, soft double-precision oracle per cell) every other radius. */
    for (int k = 0; k < COUNT(radii); k += CHECK_ON_TARGET ? 2 : 1) {
        assert_int_equal(nspp_grid_init(&G, world, cell), NSPP_OK);
        assert_int_equal(nspp_grid_add_polygon(&G, NSPP_LAYER_STATIC, poly, n, radii[k]), NSPP_OK);
        const poly_ctx c = {poly, n, (double)radii[k]};
        const cmp_stats st = compare_layer(&G, NSPP_LAYER_STATIC, oracle_poly, &c);
        assert_true(st.blocked > 0);
        assert_true(st.ambiguous * 200 <= st.cells);
        *total_blocked += st.blocked;
        /* Same polygon reversed gives the same cells: drawn in the dynamic layer, which
         * it was not touched before, or (one layer) again in the cleared static one. */
        nspp_point rev[NSPP_MAX_POLY_VERTICES];
        for (int i = 0; i < n; i++)
            rev[i] = poly[n - 1 - i];
#if NSPP_GRID_LAYERS > 1
        for (int i = 0; i < used_words(&G); i++)
            assert_int_equal(G.layer[NSPP_LAYER_DYNAMIC][i], 0);
        assert_int_equal(nspp_grid_add_polygon(&G, NSPP_LAYER_DYNAMIC, rev, n, radii[k]), NSPP_OK);
        assert_memory_equal(G.layer[0], G.layer[1], sizeof G.layer[0]);
#else
        static uint32_t forward[sizeof G.layer[0] / sizeof G.layer[0][0]];
        memcpy(forward, G.layer[0], sizeof forward);
        nspp_grid_clear(&G, NSPP_LAYER_STATIC);
        assert_int_equal(nspp_grid_add_polygon(&G, NSPP_LAYER_STATIC, rev, n, radii[k]), NSPP_OK);
        assert_memory_equal(G.layer[0], forward, sizeof forward);
#endif
    }
}

static void test_grid_polygon_l_u_star_match_oracle(void **state)
{
    (void)state;
    int blocked = 0;
    const nspp_rect worlds[] = {R(0, 0, 480, 480), R(-13, 7, 470, 470)};
    const int32_t cells[] = {4, 5, 1, 7};
    for (int w = 0; w < COUNT(worlds); w++)
        for (int c = 0; c < COUNT(cells); c++) {
            if (cells[c] == 1 && w == 1)
                continue; /* 1-px cells: one world is enough (and capacity limits it) */
            /* On the target, where a pass over 65 536 cells with the soft double-precision
             * oracle takes seconds: the first world, 5- and 7-px cells. */
            if (CHECK_ON_TARGET && (w == 1 || cells[c] == 1 || cells[c] == 4))
                continue;
            nspp_rect world = worlds[w];
            if (cells[c] == 1)
                world = R(60, 90, 316, 346); /* 256 x 256 cells: exactly the capacity */
            check_polygon(L_SHAPE, COUNT(L_SHAPE), cells[c], world, &blocked);
            check_polygon(U_SHAPE, COUNT(U_SHAPE), cells[c], world, &blocked);
            check_polygon(STAR, COUNT(STAR), cells[c], world, &blocked);
            check_polygon(SLIVER, COUNT(SLIVER), cells[c], world, &blocked);
        }
    assert_true(blocked > (CHECK_ON_TARGET ? 2000 : 10000));
}

static void test_grid_polygon_exact_ties_blocked(void **state)
{
    (void)state;
    /* Square [40, 80]^2, 4-px cells: centres at 4k + 2. */
    const nspp_point sq[] = {{40, 40}, {80, 40}, {80, 80}, {40, 80}};
    assert_int_equal(nspp_grid_init(&G, R(0, 0, 160, 160), 4), NSPP_OK);
    assert_int_equal(nspp_grid_add_polygon(&G, NSPP_LAYER_STATIC, sq, 4, 6.0f), NSPP_OK);
    assert_true(nspp_grid_cell_blocked(&G, 21, 15));  /* centre (86, 62): exactly 6 from x = 80 */
    assert_false(nspp_grid_cell_blocked(&G, 22, 15)); /* (90, 62): 10 away */
    assert_true(nspp_grid_cell_blocked(&G, 8, 15));   /* (34, 62): exactly 6 from x = 40 */
    assert_false(nspp_grid_cell_blocked(&G, 21, 21)); /* (86, 86): sqrt 72 from the corner */
    assert_int_equal(nspp_grid_init(&G, R(0, 0, 160, 160), 4), NSPP_OK);
    assert_int_equal(nspp_grid_add_polygon(&G, NSPP_LAYER_STATIC, sq, 4, 10.0f), NSPP_OK);
    assert_true(nspp_grid_cell_blocked(&G, 21, 21));  /* (86, 88): 6-8-10 from (80, 80) */
    assert_false(nspp_grid_cell_blocked(&G, 21, 22)); /* (86, 90): 6, 10 -> 11.7 */
}

static void test_grid_polygon_zero_radius_boundary_centres(void **state)
{
    (void)state;
    /* Edges through cell centres: centres on the boundary count as inside. */
    const nspp_point tri[] = {{2, 2}, {42, 2}, {2, 42}};
    assert_int_equal(nspp_grid_init(&G, R(0, 0, 60, 60), 4), NSPP_OK);
    assert_int_equal(nspp_grid_add_polygon(&G, NSPP_LAYER_STATIC, tri, 3, 0.0f), NSPP_OK);
    for (int j = 0; j < G.h; j++)
        for (int i = 0; i < G.w; i++)
            assert_int_equal(nspp_grid_cell_blocked(&G, i, j), i + j <= 10);
}

static void test_grid_polygon_clamped_to_grid(void **state)
{
    (void)state;
    /* Polygon mostly outside the grid (and one far outside): only the bbox part inside
     * is scanned and written. */
    const nspp_point big[] = {{-1000, -1000}, {30, -1000}, {30, 30}, {-1000, 30}};
    assert_int_equal(nspp_grid_init(&G, R(0, 0, 100, 100), 4), NSPP_OK);
    assert_int_equal(nspp_grid_add_polygon(&G, NSPP_LAYER_STATIC, big, 4, 4.0f), NSPP_OK);
    const poly_ctx c = {big, 4, 4.0};
    compare_layer(&G, NSPP_LAYER_STATIC, oracle_poly, &c);
    const nspp_point far[] = {{5000, 5000}, {6000, 5000}, {6000, 6000}};
    nspp_grid_clear(&G, NSPP_LAYER_STATIC);
    assert_int_equal(nspp_grid_add_polygon(&G, NSPP_LAYER_STATIC, far, 3, 100.0f), NSPP_OK);
    for (int i = 0; i < used_words(&G); i++)
        assert_int_equal(G.layer[0][i], 0);
}

static void test_grid_polygon_statuses(void **state)
{
    (void)state;
    assert_int_equal(nspp_grid_init(&G, R(0, 0, 100, 100), 4), NSPP_OK);
    const nspp_point bow[] = {{10, 10}, {50, 50}, {50, 10}, {10, 50}};
    assert_int_equal(nspp_grid_add_polygon(&G, NSPP_LAYER_STATIC, bow, 4, 1.0f), NSPP_ERR_INVALID);
    const nspp_point two[] = {{10, 10}, {50, 50}};
    assert_int_equal(nspp_grid_add_polygon(&G, NSPP_LAYER_STATIC, two, 2, 1.0f), NSPP_ERR_INVALID);
    const nspp_point tri[] = {{10, 10}, {50, 10}, {10, 50}};
    assert_int_equal(nspp_grid_add_polygon(&G, NSPP_LAYER_STATIC, tri, 3, -1.0f), NSPP_ERR_INVALID);
    assert_int_equal(nspp_grid_add_polygon(&G, NSPP_LAYER_STATIC, tri, 3, NAN), NSPP_ERR_INVALID);
    assert_int_equal(nspp_grid_add_polygon(&G, NSPP_LAYER_STATIC, tri, 3, INFINITY), NSPP_ERR_INVALID);
    const int32_t M = (int32_t)NSPP_GEOM_MAX_COORD;
    const nspp_point huge[] = {{10, 10}, {M + 1, 10}, {10, 50}};
    assert_int_equal(nspp_grid_add_polygon(&G, NSPP_LAYER_STATIC, huge, 3, 1.0f), NSPP_ERR_RANGE);
    static nspp_point many[NSPP_MAX_POLY_VERTICES + 1];
    for (int n = NSPP_MAX_POLY_VERTICES; n <= NSPP_MAX_POLY_VERTICES + 1; n++) {
        for (int i = 0; i < n; i++) {
            const double a = 2.0 * 3.14159265358979 * i / n;
            many[i] = P((int32_t)lround(50 + 40 * cos(a)), (int32_t)lround(50 + 40 * sin(a)));
        }
        /* Rounded to integers a 64-gon on r = 40 stays simple (no repeated vertex). */
        assert_int_equal(nspp_geom_polygon_validate(many, n),
                         n <= NSPP_MAX_POLY_VERTICES ? NSPP_OK : NSPP_ERR_CAPACITY);
        assert_int_equal(nspp_grid_add_polygon(&G, NSPP_LAYER_STATIC, many, n, 0.0f),
                         n <= NSPP_MAX_POLY_VERTICES ? NSPP_OK : NSPP_ERR_CAPACITY);
    }
    /* The 64-gon (exactly at capacity) was rasterised. */
    assert_true(nspp_grid_cell_blocked(&G, 12, 12));
}

typedef struct disk_ctx {
    double x, y, r;
} disk_ctx;

static double oracle_disk(const void *ctx, double px, double py)
{
    const disk_ctx *c = ctx;
    return hypot(px - c->x, py - c->y) - c->r;
}

static void test_grid_disks_match_oracle(void **state)
{
    (void)state;
    uint64_t s = 2024;
    int blocked = 0;
    for (int k = 0; k < (CHECK_ON_TARGET ? 30 : 150); k++) { /* emulated target: 30 */
        const int32_t cell = rng_range(&s, 1, 9);
        assert_int_equal(nspp_grid_init(&G, R(-20, -30, 200, 180), cell), NSPP_OK);
        /* Integer, half-integer and arbitrary centres; some off the grid. */
        float x = (float)rng_range(&s, -60, 240), y = (float)rng_range(&s, -60, 220);
        if (k % 3 == 1) {
            x += 0.5f;
            y += 0.5f;
        } else if (k % 3 == 2) {
            x += (float)rng_unit(&s);
            y += (float)rng_unit(&s);
        }
        const float r = k % 5 == 0 ? (float)rng_range(&s, 0, 40) : (float)(rng_unit(&s) * 45.0);
        assert_int_equal(nspp_grid_add_disk(&G, DRAW, V(x, y), r), NSPP_OK);
        const disk_ctx c = {x, y, r};
        const cmp_stats st = compare_layer(&G, DRAW, oracle_disk, &c);
        blocked += st.blocked;
        assert_true(st.ambiguous <= 2);
    }
    assert_true(blocked > (CHECK_ON_TARGET ? 1000 : 5000));
}

static void test_grid_disk_statuses(void **state)
{
    (void)state;
    assert_int_equal(nspp_grid_init(&G, R(0, 0, 100, 100), 4), NSPP_OK);
    assert_int_equal(nspp_grid_add_disk(&G, NSPP_LAYER_STATIC, V(50, 50), -0.5f), NSPP_ERR_INVALID);
    assert_int_equal(nspp_grid_add_disk(&G, NSPP_LAYER_STATIC, V(50, 50), NAN), NSPP_ERR_INVALID);
    assert_int_equal(nspp_grid_add_disk(&G, NSPP_LAYER_STATIC, V(NAN, 50), 1.0f), NSPP_ERR_INVALID);
    assert_int_equal(nspp_grid_add_disk(&G, NSPP_LAYER_STATIC, V(50, INFINITY), 1.0f), NSPP_ERR_INVALID);
    for (int i = 0; i < used_words(&G); i++)
        assert_int_equal(G.layer[0][i], 0);
    /* Exact ties: centre (10, 10) of cell (2, 2) at exactly 4 from (14, 10) and (10, 6). */
    assert_int_equal(nspp_grid_add_disk(&G, NSPP_LAYER_STATIC, V(14, 10), 4.0f), NSPP_OK);
    assert_true(nspp_grid_cell_blocked(&G, 2, 2));
    assert_true(nspp_grid_cell_blocked(&G, 4, 2));
    assert_false(nspp_grid_cell_blocked(&G, 2, 1));
#if NSPP_GRID_LAYERS > 1
    /* Far away: nothing. */
    assert_int_equal(nspp_grid_add_disk(&G, NSPP_LAYER_DYNAMIC, V(-500, 50), 30.0f), NSPP_OK);
    for (int i = 0; i < used_words(&G); i++)
        assert_int_equal(G.layer[1][i], 0);
#endif
}

typedef struct rect_ctx {
    nspp_rect r;
    double rad;
} rect_ctx;

static double oracle_rect(const void *ctx, double px, double py)
{
    const rect_ctx *c = ctx;
    /* Distance from an inside point to the nearest side (negative outside): blocked
     * iff it is <= rad. */
    double d = px - c->r.x0;
    d = fmin(d, c->r.x1 - px);
    d = fmin(d, py - c->r.y0);
    d = fmin(d, c->r.y1 - py);
    return d - c->rad;
}

static void test_grid_boundary_rect_matches_oracle(void **state)
{
    (void)state;
    const float radii[] = {0.0f, 2.0f, 20.0f, 22.5f, 13.3f};
    const nspp_rect rects[] = {R(0, 0, 200, 160), R(-13, 7, 190, 170), R(10, 10, 50, 50)};
    const int32_t cells[] = {4, 5, 3};
    for (int a = 0; a < COUNT(rects); a++)
        for (int b = 0; b < COUNT(radii); b++)
            for (int k = 0; k < COUNT(cells); k++) {
                assert_int_equal(nspp_grid_init(&G, rects[0], cells[k]), NSPP_OK);
                assert_int_equal(nspp_grid_add_boundary_rect(&G, NSPP_LAYER_STATIC, rects[a], radii[b]), NSPP_OK);
                const rect_ctx c = {rects[a], radii[b]};
                const cmp_stats st = compare_layer(&G, NSPP_LAYER_STATIC, oracle_rect, &c);
                /* (The world rect itself with radius < half a cell blocks nothing.) */
                assert_true(st.blocked > 0 || (a == 0 && radii[b] < 0.5f * (float)cells[k]));
                assert_int_equal(st.ambiguous, 0);
            }
    /* Exact tie: 880 map, radius 22, 4-px cells: centre 22 is blocked, 26 free. */
    assert_int_equal(nspp_grid_init(&G, R(0, 0, 880, 880), 4), NSPP_OK);
    assert_int_equal(nspp_grid_add_boundary_rect(&G, NSPP_LAYER_STATIC, R(0, 0, 880, 880), 22.0f), NSPP_OK);
    assert_true(nspp_grid_cell_blocked(&G, 5, 100));
    assert_false(nspp_grid_cell_blocked(&G, 6, 100));
    assert_true(nspp_grid_cell_blocked(&G, 214, 100)); /* centre 858 = 880 - 22 */
    assert_false(nspp_grid_cell_blocked(&G, 213, 100));
    /* Statuses. */
    assert_int_equal(nspp_grid_add_boundary_rect(&G, NSPP_LAYER_STATIC, R(0, 0, 880, 880), -1.0f), NSPP_ERR_INVALID);
    assert_int_equal(nspp_grid_add_boundary_rect(&G, NSPP_LAYER_STATIC, R(0, 0, 880, 880), NAN), NSPP_ERR_INVALID);
    assert_int_equal(nspp_grid_add_boundary_rect(&G, NSPP_LAYER_STATIC, R(5, 0, 5, 880), 1.0f), NSPP_ERR_INVALID);
    /* Radius wider than half the rect: everything blocked. */
    nspp_grid_clear(&G, NSPP_LAYER_STATIC);
    assert_int_equal(nspp_grid_add_boundary_rect(&G, NSPP_LAYER_STATIC, R(0, 0, 880, 880), 500.0f), NSPP_OK);
    for (int j = 0; j < G.h; j++)
        for (int i = 0; i < G.w; i++)
            assert_true(nspp_grid_cell_blocked(&G, i, j));
}

typedef struct circ_ctx {
    double x, y, R, rad;
} circ_ctx;

static double oracle_circle(const void *ctx, double px, double py)
{
    const circ_ctx *c = ctx;
    /* blocked iff |p - c| >= R - rad, i.e. (R - rad) - |p - c| <= 0 */
    return (c->R - c->rad) - hypot(px - c->x, py - c->y);
}

static void test_grid_boundary_circle_matches_oracle(void **state)
{
    (void)state;
    const float radii[] = {0.0f, 2.0f, 20.0f, 22.5f, 13.3f};
    const circ_ctx shapes[] = {{100, 80, 80, 0}, {96.5, 83.25, 61.7, 0}, {0, 0, 150, 0}};
    const int32_t cells[] = {4, 5, 3};
    for (int a = 0; a < COUNT(shapes); a++)
        for (int b = 0; b < COUNT(radii); b++)
            for (int k = 0; k < COUNT(cells); k++) {
                assert_int_equal(nspp_grid_init(&G, R(0, 0, 200, 160), cells[k]), NSPP_OK);
                assert_int_equal(nspp_grid_add_boundary_circle(&G, DRAW,
                                                               V((float)shapes[a].x, (float)shapes[a].y),
                                                               (float)shapes[a].R, radii[b]),
                                 NSPP_OK);
                circ_ctx c = shapes[a];
                c.R = (float)c.R;
                c.rad = radii[b];
                const cmp_stats st = compare_layer(&G, DRAW, oracle_circle, &c);
                assert_true(st.blocked > 0);
                assert_true(st.ambiguous <= 2);
            }
    /* Exact tie: circle R = 440 at (442, 442), radius 20, 4-px cells: the centre
     * (22, 442) of cell (5, 110) is exactly R - radius = 420 away. */
    assert_int_equal(nspp_grid_init(&G, R(0, 0, 880, 880), 4), NSPP_OK);
    assert_int_equal(nspp_grid_add_boundary_circle(&G, NSPP_LAYER_STATIC, V(442, 442), 440.0f, 20.0f), NSPP_OK);
    assert_true(nspp_grid_cell_blocked(&G, 5, 110));  /* (22, 442): exactly 420 = R - radius */
    assert_false(nspp_grid_cell_blocked(&G, 6, 110)); /* (26, 442): 416 */
    assert_true(nspp_grid_cell_blocked(&G, 0, 0));
    assert_false(nspp_grid_cell_blocked(&G, 110, 110));
    /* Statuses. */
    assert_int_equal(nspp_grid_add_boundary_circle(&G, NSPP_LAYER_STATIC, V(1, 1), 0.0f, 1.0f), NSPP_ERR_INVALID);
    assert_int_equal(nspp_grid_add_boundary_circle(&G, NSPP_LAYER_STATIC, V(1, 1), -5.0f, 1.0f), NSPP_ERR_INVALID);
    assert_int_equal(nspp_grid_add_boundary_circle(&G, NSPP_LAYER_STATIC, V(1, 1), 5.0f, -1.0f), NSPP_ERR_INVALID);
    assert_int_equal(nspp_grid_add_boundary_circle(&G, NSPP_LAYER_STATIC, V(NAN, 1), 5.0f, 1.0f), NSPP_ERR_INVALID);
    assert_int_equal(nspp_grid_add_boundary_circle(&G, NSPP_LAYER_STATIC, V(1, 1), NAN, 1.0f), NSPP_ERR_INVALID);
    /* Radius >= R: everything blocked. */
    nspp_grid_clear(&G, NSPP_LAYER_STATIC);
    assert_int_equal(nspp_grid_add_boundary_circle(&G, NSPP_LAYER_STATIC, V(440, 440), 30.0f, 30.0f), NSPP_OK);
    for (int j = 0; j < G.h; j++)
        for (int i = 0; i < G.w; i++)
            assert_true(nspp_grid_cell_blocked(&G, i, j));
}

/* ------------------------------------------------------------------ segment queries */

/* Independent touched-cell oracle: for each closed column of cells, the exact y-range of
 * the closed segment over that column's x-interval (rationals with denominator dx), then
 * every closed row meeting it. Returns true when any touched cell is blocked (cells
 * outside the grid count as blocked). Coordinates relative to the grid origin. */
static bool oracle_touched_blocked(const nspp_grid *g, nspp_point a, nspp_point b, int *touched)
{
    const int64_t c = g->cell_px;
    int64_t xa = (int64_t)a.x - g->world.x0, ya = (int64_t)a.y - g->world.y0;
    int64_t xb = (int64_t)b.x - g->world.x0, yb = (int64_t)b.y - g->world.y0;
    if (xb < xa) {
        int64_t t = xa;
        xa = xb;
        xb = t;
        t = ya;
        ya = yb;
        yb = t;
    }
    const int64_t dx = xb - xa, dy = yb - ya;
    bool hit = false;
    *touched = 0;
    for (int64_t i = -2; i <= g->w + 1; i++) {
        const int64_t lo = xa > i * c ? xa : i * c;
        const int64_t hi = xb < (i + 1) * c ? xb : (i + 1) * c;
        if (lo > hi)
            continue;
        /* y-range over [lo, hi] as numerators over den. */
        int64_t ylo, yhi, den;
        if (dx == 0) {
            ylo = ya < yb ? ya : yb;
            yhi = ya < yb ? yb : ya;
            den = 1;
        } else {
            const int64_t y1 = ya * dx + (lo - xa) * dy, y2 = ya * dx + (hi - xa) * dy;
            ylo = y1 < y2 ? y1 : y2;
            yhi = y1 < y2 ? y2 : y1;
            den = dx;
        }
        for (int64_t j = -2; j <= g->h + 1; j++) {
            if (j * c * den <= yhi && (j + 1) * c * den >= ylo) {
                (*touched)++;
                if (nspp_grid_cell_blocked(g, (int32_t)i, (int32_t)j))
                    hit = true;
            }
        }
    }
    return hit;
}

/* Dense sampling oracle: points every ~1/64 px along the segment, each counted in every
 * closed cell that contains it, plus every grid vertex exactly on the segment (integer
 * orientation test) counted in its four cells. Finds a subset of the touched cells. */
static bool closed_cells_blocked_at(const nspp_grid *g, double x, double y)
{
    const double c = g->cell_px;
    const double fx = (x - g->world.x0) / c, fy = (y - g->world.y0) / c;
    const int i = (int)floor(fx), j = (int)floor(fy);
    const int i2 = (fx == floor(fx)) ? i - 1 : i, j2 = (fy == floor(fy)) ? j - 1 : j;
    return nspp_grid_cell_blocked(g, i, j) || nspp_grid_cell_blocked(g, i2, j) || nspp_grid_cell_blocked(g, i, j2) ||
           nspp_grid_cell_blocked(g, i2, j2);
}

/* Naive sampling in half-open cells only (what a DDA without corner handling sees). */
static bool naive_sampled_blocked(const nspp_grid *g, nspp_point a, nspp_point b)
{
    const double len = hypot(b.x - a.x, b.y - a.y);
    const int n = (int)(len * 64.0) + 2;
    for (int k = 0; k <= n; k++) {
        const double t = (double)k / n;
        const double x = a.x + t * (b.x - a.x), y = a.y + t * (b.y - a.y);
        if (nspp_grid_cell_blocked(g, (int)floor((x - g->world.x0) / g->cell_px),
                                   (int)floor((y - g->world.y0) / g->cell_px)))
            return true;
    }
    return false;
}

static bool oracle_sampled_blocked(const nspp_grid *g, nspp_point a, nspp_point b)
{
    const double len = hypot(b.x - a.x, b.y - a.y);
    const int n = (int)(len * 64.0) + 2;
    for (int k = 0; k <= n; k++) {
        const double t = (double)k / n;
        if (closed_cells_blocked_at(g, a.x + t * (b.x - a.x), a.y + t * (b.y - a.y)))
            return true;
    }
    /* Exact grid vertices on the segment. */
    const int32_t c = g->cell_px;
    const int32_t minx = a.x < b.x ? a.x : b.x, maxx = a.x < b.x ? b.x : a.x;
    const int32_t miny = a.y < b.y ? a.y : b.y, maxy = a.y < b.y ? b.y : a.y;
    for (int32_t i = 0; i <= g->w; i++) {
        const int32_t vx = g->world.x0 + i * c;
        if (vx < minx || vx > maxx)
            continue;
        for (int32_t j = 0; j <= g->h; j++) {
            const int32_t vy = g->world.y0 + j * c;
            if (vy < miny || vy > maxy)
                continue;
            if (nspp_geom_orient(a, b, P(vx, vy)) == 0 && closed_cells_blocked_at(g, vx, vy))
                return true;
        }
    }
    return false;
}

static void fill_random(nspp_grid *g, uint64_t *s, int permille)
{
    nspp_grid_clear(g, NSPP_LAYER_STATIC);
    nspp_grid_clear(g, NSPP_LAYER_DYNAMIC);
    for (int j = 0; j < g->h; j++)
        for (int i = 0; i < g->w; i++)
            if (rng_range(s, 0, 999) < permille)
                assert_int_equal(nspp_grid_add_disk(g, (nspp_layer)(rng_next(s) & (NSPP_GRID_LAYERS > 1 ? 1u : 0u)),
                                                    nspp_grid_cell_centre(g, i, j),
                                                    0.0f),
                                 NSPP_OK);
}

/* One random segment of a given family, endpoints inside (or near) the grid. */
static void random_segment(const nspp_grid *g, uint64_t *s, int family, nspp_point *a, nspp_point *b)
{
    const int32_t c = g->cell_px;
    const int32_t x0 = g->world.x0, y0 = g->world.y0;
    const int32_t X = g->w * c, Y = g->h * c;
    const int32_t maxlen = 14 * c;
    *a = P(x0 + rng_range(s, -2, X + 2), y0 + rng_range(s, -2, Y + 2));
    switch (family) {
    case 0: /* arbitrary */
        *b = P(a->x + rng_range(s, -maxlen, maxlen), a->y + rng_range(s, -maxlen, maxlen));
        break;
    case 1: /* axis-aligned, half of them on a grid line */
        if (rng_next(s) & 1u)
            a->x = x0 + c * rng_range(s, 0, g->w);
        if (rng_next(s) & 1u)
            a->y = y0 + c * rng_range(s, 0, g->h);
        if (rng_next(s) & 1u)
            *b = P(a->x, a->y + rng_range(s, -maxlen, maxlen));
        else
            *b = P(a->x + rng_range(s, -maxlen, maxlen), a->y);
        break;
    case 2: { /* 45 degrees, often through cell corners */
        if (rng_next(s) & 1u)
            *a = P(x0 + c * rng_range(s, 0, g->w), y0 + c * rng_range(s, 0, g->h) + (int32_t)(rng_next(s) % 2u));
        const int32_t k = rng_range(s, -maxlen, maxlen);
        *b = (rng_next(s) & 1u) ? P(a->x + k, a->y + k) : P(a->x + k, a->y - k);
        break;
    }
    case 3: { /* through a grid vertex with a small rational slope, sometimes ending on it */
        const nspp_point v = P(x0 + c * rng_range(s, 1, g->w - 1), y0 + c * rng_range(s, 1, g->h - 1));
        const int32_t p = rng_range(s, -5, 5), q = rng_range(s, -5, 5);
        const int32_t s1 = rng_range(s, 0, 3 * c), s2 = rng_range(s, 0, 3 * c);
        *a = P(v.x - s1 * p, v.y - s1 * q);
        *b = P(v.x + s2 * p, v.y + s2 * q);
        break;
    }
    default: /* grazing: endpoints on grid lines, short */
        *a = P(x0 + c * rng_range(s, 0, g->w), a->y);
        *b = P(a->x + rng_range(s, -3 * c, 3 * c), y0 + c * rng_range(s, 0, g->h));
        if (abs(b->y - a->y) > 4 * c)
            b->y = a->y + (b->y > a->y ? 1 : -1) * rng_range(s, 0, 4 * c);
        break;
    }
}

static void test_grid_segment_matches_touched_cells_random(void **state)
{
    (void)state;
    uint64_t s = 99;
    const nspp_rect worlds[] = {R(0, 0, 160, 120), R(-13, 7, 150, 130), R(3, -5, 100, 90)};
    const int32_t cells[] = {4, 5, 1, 7};
    int runs = 0, blocked_cnt = 0, free_cnt = 0, sampled_blocked = 0, corner_only = 0;
    /* Segments per random fill: 110 (7 920 in all); 10 on the target, where the three
     * exact oracles per segment take half a minute at 110. */
    const int per_fill = CHECK_ON_TARGET ? 10 : 110;
    for (int wi = 0; wi < COUNT(worlds); wi++)
        for (int ci = 0; ci < COUNT(cells); ci++) {
            nspp_rect world = worlds[wi];
            if (cells[ci] == 1)
                world = R(world.x0, world.y0, world.x0 + 40, world.y0 + 36);
            assert_int_equal(nspp_grid_init(&G, world, cells[ci]), NSPP_OK);
            for (int rep = 0; rep < 6; rep++) {
                fill_random(&G, &s, rep < 3 ? 15 : 60);
                for (int k = 0; k < per_fill; k++) {
                    nspp_point a, b;
                    random_segment(&G, &s, k % 5, &a, &b);
                    const bool got = nspp_grid_segment_free(&G, a, b);
                    int touched;
                    const bool exact_hit = oracle_touched_blocked(&G, a, b, &touched);
                    const bool sampled_hit = oracle_sampled_blocked(&G, a, b);
                    /* Sampling finds a subset of the exact touched cells. */
                    if (sampled_hit && !exact_hit)
                        fail_msg("oracles disagree on (%d,%d)-(%d,%d)", a.x, a.y, b.x, b.y);
                    /* Never free when a sample meets a blocked cell... */
                    if (sampled_hit && got)
                        fail_msg("free through a sampled blocked cell: (%d,%d)-(%d,%d) cell %d", a.x, a.y, b.x, b.y,
                                 G.cell_px);
                    /* ...and blocked only when a touched cell is blocked. */
                    if (got == exact_hit)
                        fail_msg("segment (%d,%d)-(%d,%d) cell %d: free=%d, oracle touched-blocked=%d (%d cells)",
                                 a.x, a.y, b.x, b.y, G.cell_px, got, exact_hit, touched);
                    /* Symmetric in its endpoints. */
                    assert_int_equal(nspp_grid_segment_free(&G, b, a), got);
                    runs++;
                    blocked_cnt += !got;
                    free_cnt += got;
                    sampled_blocked += sampled_hit;
                    corner_only += exact_hit && !naive_sampled_blocked(&G, a, b);
                }
            }
        }
    assert_true(runs >= 72 * per_fill);
    assert_true(free_cnt > runs / 5);
    assert_true(blocked_cnt > runs / 5);
    /* The families really exercise closed-cell contacts (corners, lines, endpoints). */
    assert_true(corner_only > runs / 80);
    print_message("segments: %d (free %d, blocked %d, sampled-blocked %d, blocked only by a corner/line contact %d)\n",
                  runs, free_cnt, blocked_cnt, sampled_blocked, corner_only);
}

/* Grids at and past NSPP_GRID_SPAN_LIMIT px: exactly 2^14 px wide takes the 32-bit walk,
 * one cell more (and a 40 000 px world) the int64 one (NSPP_GRID_WIDE 1, the host
 * default); both must match the exact touched-cell oracle. */
static void test_grid_segment_wide_grids_match_oracle(void **state)
{
    (void)state;
    const nspp_rect worlds[] = {R(0, 0, NSPP_GRID_SPAN_LIMIT, 5120), R(-7, 3, NSPP_GRID_SPAN_LIMIT - 7, 5123),
                                R(0, 0, NSPP_GRID_SPAN_LIMIT + 1, 5120), R(-20000, -11, 20000, 12000)};
    const int32_t cells[] = {512, 512, 512, 1000};
    uint64_t s = 31;
    int runs = 0, n_free = 0;
    for (int wi = 0; wi < COUNT(worlds); wi++) {
        if (!NSPP_GRID_WIDE && wi >= 2) { /* past the span limit: test_grid_span_limit */
            assert_int_equal(nspp_grid_init(&G, worlds[wi], cells[wi]), NSPP_ERR_RANGE);
            continue;
        }
        assert_int_equal(nspp_grid_init(&G, worlds[wi], cells[wi]), NSPP_OK);
        for (int rep = 0; rep < 4; rep++) {
            fill_random(&G, &s, rep < 2 ? 15 : 60);
            for (int k = 0; k < 150; k++) {
                nspp_point a, b;
                random_segment(&G, &s, k % 5, &a, &b);
                int touched;
                const bool got = nspp_grid_segment_free(&G, a, b);
                if (got == oracle_touched_blocked(&G, a, b, &touched))
                    fail_msg("segment (%d,%d)-(%d,%d) on world %d: free=%d (%d cells)", a.x, a.y, b.x, b.y, wi, got,
                             touched);
                assert_int_equal(nspp_grid_segment_free(&G, b, a), got);
                runs++;
                n_free += got;
            }
        }
    }
    assert_true(n_free > runs / 5 && n_free < runs - runs / 5);
}

static void block(nspp_grid *g, int32_t i, int32_t j)
{
    assert_int_equal(nspp_grid_add_disk(g, NSPP_LAYER_STATIC, nspp_grid_cell_centre(g, i, j), 0.0f), NSPP_OK);
}

static void test_grid_segment_blocked_by_diagonal_corner(void **state)
{
    (void)state;
    assert_int_equal(nspp_grid_init(&G, R(0, 0, 80, 80), 4), NSPP_OK);
    block(&G, 5, 5); /* covers [20, 24]^2 */
    /* Anti-diagonal through the corner (24, 24) of the blocked cell: touches it. */
    assert_false(nspp_grid_segment_free(&G, P(27, 21), P(21, 27)));
    /* Main diagonal through corner (24, 24) from the other side, starting past it. */
    assert_false(nspp_grid_segment_free(&G, P(30, 30), P(24, 24)));
    assert_true(nspp_grid_segment_free(&G, P(30, 30), P(25, 25)));
    /* One pixel off the corner: free. */
    assert_true(nspp_grid_segment_free(&G, P(28, 21), P(22, 27)));
    /* Through the far corner (20, 24) with slope 1/2 going up-left: touches. */
    assert_false(nspp_grid_segment_free(&G, P(12, 28), P(28, 20)));
    assert_false(nspp_grid_segment_free(&G, P(12, 30), P(28, 22))); /* through (24, 24) */
    assert_true(nspp_grid_segment_free(&G, P(12, 31), P(28, 23)));  /* passes (24, 25) */
    /* Along the grid line x = 24 (the cell's right edge): touches the cell. */
    assert_false(nspp_grid_segment_free(&G, P(24, 2), P(24, 60)));
    assert_true(nspp_grid_segment_free(&G, P(25, 2), P(25, 60)));
    /* Along y = 20 (its bottom edge) and ending exactly at the corner (20, 20). */
    assert_false(nspp_grid_segment_free(&G, P(2, 20), P(20, 20)));
    assert_true(nspp_grid_segment_free(&G, P(2, 20), P(19, 20)));
    /* Point queries: a pixel on the blocked cell's corner. */
    assert_false(nspp_grid_segment_free(&G, P(24, 24), P(24, 24)));
    assert_true(nspp_grid_segment_free(&G, P(25, 25), P(25, 25)));
    /* A long segment crossing the whole grid through the cell. */
    assert_false(nspp_grid_segment_free(&G, P(2, 2), P(78, 78)));
    assert_false(nspp_grid_segment_free(&G, P(1, 26), P(79, 18))); /* y = 23.6 at x = 24 */
    assert_true(nspp_grid_segment_free(&G, P(1, 27), P(79, 19)));  /* y = 24.6 at x = 24, 25.1 at 20 */
}

static void test_grid_segment_outside_and_edges(void **state)
{
    (void)state;
    assert_int_equal(nspp_grid_init(&G, R(-10, -10, 70, 70), 4), NSPP_OK);
    assert_true(nspp_grid_segment_free(&G, P(-9, -9), P(69, 69)));
    assert_false(nspp_grid_segment_free(&G, P(-10, 5), P(30, 5))); /* starts on the grid edge */
    assert_false(nspp_grid_segment_free(&G, P(5, 5), P(70, 5)));   /* ends on the far edge */
    assert_false(nspp_grid_segment_free(&G, P(-50, 5), P(-20, 5)));
    assert_false(nspp_grid_segment_free(&G, P(5, 5), P(INT32_MAX, INT32_MIN)));
    assert_false(nspp_grid_segment_free(&G, P(INT32_MIN, 5), P(5, 5)));
    /* Layers combine: a dynamic cell blocks too, and clearing it frees the segment. */
    assert_int_equal(nspp_grid_add_disk(&G, DRAW, V(32, 32), 0.0f), NSPP_OK); /* a cell centre */
    assert_false(nspp_grid_segment_free(&G, P(-9, -9), P(69, 69)));
    nspp_grid_clear(&G, DRAW);
    assert_true(nspp_grid_segment_free(&G, P(-9, -9), P(69, 69)));
}

static void test_grid_segment_long_on_full_map(void **state)
{
    (void)state;
    /* The paper's map: boundary dilated by 22, an L obstacle; segments across it. */
    assert_int_equal(nspp_grid_init(&G, R(0, 0, 880, 880), 4), NSPP_OK);
    assert_int_equal(nspp_grid_add_boundary_rect(&G, NSPP_LAYER_STATIC, R(0, 0, 880, 880), 22.0f), NSPP_OK);
    assert_int_equal(nspp_grid_add_polygon(&G, NSPP_LAYER_STATIC, L_SHAPE, COUNT(L_SHAPE), 22.0f), NSPP_OK);
    uint64_t s = 5;
    int n_free = 0;
    for (int k = 0; k < 300; k++) {
        const nspp_point a = P(rng_range(&s, 0, 880), rng_range(&s, 0, 880));
        const nspp_point b = P(rng_range(&s, 0, 880), rng_range(&s, 0, 880));
        int touched;
        const bool hit = oracle_touched_blocked(&G, a, b, &touched);
        assert_int_equal(nspp_grid_segment_free(&G, a, b), !hit);
        n_free += !hit;
    }
    assert_true(n_free > 30);
}

#if NSPP_GRID_EXTERNAL
/* A view (nspp_grid_view) of a grid's static words answers every query as the grid
 * itself; too few words is NSPP_ERR_INVALID; with a dynamic layer, a view wider than the
 * grid's own capacity is NSPP_ERR_CAPACITY with the cells it needed. */
static nspp_grid V_GRID;
static uint32_t words_copy[NSPP_GRID_WORDS];
static void test_grid_view_equals_its_grid(void **state)
{
    (void)state;
    assert_int_equal(nspp_grid_init(&G, R(0, 0, 880, 880), 4), NSPP_OK);
    assert_int_equal(nspp_grid_add_boundary_rect(&G, NSPP_LAYER_STATIC, R(0, 0, 880, 880), 22.0f), NSPP_OK);
    assert_int_equal(nspp_grid_add_polygon(&G, NSPP_LAYER_STATIC, L_SHAPE, COUNT(L_SHAPE), 22.0f), NSPP_OK);
    int32_t nw = 0;
    const uint32_t *w = nspp_grid_static_words(&G, &nw);
    assert_int_equal(nw, (220 * 220 + 31) / 32);
    memcpy(words_copy, w, 4u * (size_t)nw);
    assert_int_equal(nspp_grid_view(&V_GRID, R(0, 0, 880, 880), 4, words_copy, nw - 1), NSPP_ERR_INVALID);
    assert_int_equal(nspp_grid_view(&V_GRID, R(0, 0, 880, 880), 0, words_copy, nw), NSPP_ERR_INVALID);
    assert_int_equal(nspp_grid_view(&V_GRID, R(0, 0, 880, 880), 4, words_copy, nw), NSPP_OK);
    assert_true(nspp_grid_static_words(&V_GRID, NULL) == words_copy); /* read in place */
    assert_int_equal(V_GRID.w, G.w);
    assert_int_equal(V_GRID.h, G.h);
    uint64_t s = 11;
    int n_free = 0;
    for (int k = 0; k < 400; k++) {
        const nspp_point a = P(rng_range(&s, -10, 890), rng_range(&s, -10, 890));
        const nspp_point b = P(rng_range(&s, -10, 890), rng_range(&s, -10, 890));
        assert_int_equal(nspp_grid_segment_free(&V_GRID, a, b), nspp_grid_segment_free(&G, a, b));
        assert_int_equal(nspp_grid_point_free(&V_GRID, a), nspp_grid_point_free(&G, a));
        n_free += nspp_grid_segment_free(&G, a, b);
    }
    assert_true(n_free > 30);
    for (int32_t cy = -1; cy <= G.h; cy += 7)
        for (int32_t cx = -1; cx <= G.w; cx += 5)
            assert_int_equal(nspp_grid_cell_blocked(&V_GRID, cx, cy), nspp_grid_cell_blocked(&G, cx, cy));
    nspp_grid_clear(&V_GRID, NSPP_LAYER_STATIC); /* a view's static layer is read-only: no-op */
    assert_memory_equal(words_copy, w, 4u * (size_t)nw);
    if (NSPP_GRID_LAYERS > 1) {
        /* Its dynamic layer is its own. */
        assert_int_equal(nspp_grid_add_disk(&V_GRID, NSPP_LAYER_DYNAMIC, V(440.0f, 40.0f), 8.0f), NSPP_OK);
        assert_false(nspp_grid_point_free(&V_GRID, P(440, 40)));
        assert_true(nspp_grid_point_free(&G, P(440, 40))); /* free in the static layer */
        /* Wider than the grid's own layer: the dynamic layer cannot follow. */
        static uint32_t big[(NSPP_GRID_MAX_CELLS / 32) * 2 + 64];
        const int32_t side = 4 * (int32_t)(sqrt((double)NSPP_GRID_MAX_CELLS) + 2.0);
        assert_int_equal(nspp_grid_view(&V_GRID, R(0, 0, side, side), 4, big, COUNT(big)), NSPP_ERR_CAPACITY);
        assert_true((int64_t)V_GRID.w * V_GRID.h > NSPP_GRID_MAX_CELLS);
    }
}
#endif

/* The span limit (NSPP_GRID_SPAN_LIMIT = 2^14 px): a grid exactly that wide or tall works
 * with the 32-bit walk; one px more takes the int64 walk (NSPP_GRID_WIDE 1, config.h's
 * default) or is NSPP_ERR_RANGE with the grid untouched (NSPP_GRID_WIDE 0, the firmware's
 * capacities: test_grid_fwcfg). Both answer segment queries exactly. */
static void span_check(int32_t wpx, int32_t hpx, int32_t cell, bool fits)
{
    const nspp_rect r = {0, 0, wpx, hpx};
    G.w = -1;
    const nspp_status st = nspp_grid_init(&G, r, cell);
    if (!fits && !NSPP_GRID_WIDE) {
        assert_int_equal(st, NSPP_ERR_RANGE);
        assert_int_equal(G.w, -1);
        return;
    }
    assert_int_equal(st, NSPP_OK);
    /* One blocked cell in the middle: the long diagonal through it is blocked, the
     * segments along the far edges are free (one cell in from the border). */
    const nspp_vec mid = nspp_grid_cell_centre(&G, G.w / 2, G.h / 2);
    assert_int_equal(nspp_grid_add_disk(&G, DRAW, mid, 0.5f), NSPP_OK);
    const int32_t X = G.w * cell, Y = G.h * cell;
    assert_true(!nspp_grid_segment_free(&G, P(1, 1), P(X - 1, Y - 1)) ||
                !nspp_grid_segment_free(&G, P(1, Y - 1), P(X - 1, 1)));
    assert_false(nspp_grid_segment_free(&G, P(1, (int32_t)mid.y), P(X - 1, (int32_t)mid.y)));
    if (G.h >= 3) { /* a one-cell grid is all blocked */
        assert_true(nspp_grid_segment_free(&G, P(X - 1, 1), P(1, 1)));
        assert_true(nspp_grid_segment_free(&G, P(X - 1, Y - 1), P(1, Y - 1)));
    }
    assert_false(nspp_grid_segment_free(&G, P(1, 1), P(X, 1))); /* ends on the grid's edge */
}

static void test_grid_span_limit(void **state)
{
    (void)state;
    const int32_t L = NSPP_GRID_SPAN_LIMIT;
    span_check(L, 2048, 512, true);
    span_check(2048, L, 512, true);
    span_check(L + 1, 2048, 512, false); /* 33 cells of 512 px: 16 896 px */
    span_check(2048, L + 1, 512, false);
    span_check(L - 6, 2048, 1024, true); /* 16 cells: exactly L */
    span_check(10, 10, L + 1, false);    /* one cell larger than L */
}

/* The layers this build has (NSPP_GRID_LAYERS): with one, drawing in the dynamic layer is
 * NSPP_ERR_CAPACITY and writes nothing, and clearing it leaves the static layer alone;
 * with two, the dynamic layer blocks cells and its clear frees them. */
static void test_grid_layers_of_this_build(void **state)
{
    (void)state;
    const nspp_rect world = R(0, 0, 64, 48);
    const nspp_vec c = {32.0f, 24.0f};
    const nspp_point tri[3] = {{8, 8}, {40, 8}, {8, 40}};
    assert_int_equal(nspp_grid_init(&G, world, 4), NSPP_OK);
    assert_int_equal((int)(sizeof G.layer / sizeof G.layer[0]), NSPP_GRID_LAYERS);
#if NSPP_GRID_LAYERS == 1
    assert_int_equal(nspp_grid_add_disk(&G, NSPP_LAYER_DYNAMIC, c, 9.0f), NSPP_ERR_CAPACITY);
    assert_int_equal(nspp_grid_add_polygon(&G, NSPP_LAYER_DYNAMIC, tri, 3, 1.0f), NSPP_ERR_CAPACITY);
    assert_int_equal(nspp_grid_add_boundary_rect(&G, NSPP_LAYER_DYNAMIC, world, 5.0f), NSPP_ERR_CAPACITY);
    assert_int_equal(nspp_grid_add_boundary_circle(&G, NSPP_LAYER_DYNAMIC, c, 20.0f, 5.0f), NSPP_ERR_CAPACITY);
    for (int32_t cy = 0; cy < G.h; cy++)
        for (int32_t cx = 0; cx < G.w; cx++)
            assert_false(nspp_grid_cell_blocked(&G, cx, cy));
    assert_int_equal(nspp_grid_add_disk(&G, NSPP_LAYER_STATIC, c, 9.0f), NSPP_OK);
    nspp_grid_clear(&G, NSPP_LAYER_DYNAMIC);
    assert_true(nspp_grid_cell_blocked(&G, 8, 6)); /* centre (34, 26): inside the disk */
    nspp_grid_clear(&G, NSPP_LAYER_STATIC);
    assert_false(nspp_grid_cell_blocked(&G, 8, 6));
#else
    assert_int_equal(nspp_grid_add_polygon(&G, NSPP_LAYER_DYNAMIC, tri, 3, 1.0f), NSPP_OK);
    assert_int_equal(nspp_grid_add_boundary_circle(&G, NSPP_LAYER_DYNAMIC, c, 20.0f, 5.0f), NSPP_OK);
    assert_int_equal(nspp_grid_add_disk(&G, NSPP_LAYER_DYNAMIC, c, 9.0f), NSPP_OK);
    assert_true(nspp_grid_cell_blocked(&G, 8, 6));
    nspp_grid_clear(&G, NSPP_LAYER_DYNAMIC);
    for (int32_t cy = 0; cy < G.h; cy++)
        for (int32_t cx = 0; cx < G.w; cx++)
            assert_false(nspp_grid_cell_blocked(&G, cx, cy));
#endif
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_grid_init_statuses),
#if NSPP_GRID_EXTERNAL
        cmocka_unit_test(test_grid_view_equals_its_grid),
#endif
        cmocka_unit_test(test_grid_capacity_exact_and_one_over),
        cmocka_unit_test(test_grid_null_asserts),
        cmocka_unit_test(test_grid_cell_of_and_centre),
        cmocka_unit_test(test_grid_point_free_and_layers),
        cmocka_unit_test(test_grid_point_free_matches_cell_of),
        cmocka_unit_test(test_grid_polygon_l_u_star_match_oracle),
        cmocka_unit_test(test_grid_polygon_exact_ties_blocked),
        cmocka_unit_test(test_grid_polygon_zero_radius_boundary_centres),
        cmocka_unit_test(test_grid_polygon_clamped_to_grid),
        cmocka_unit_test(test_grid_polygon_statuses),
        cmocka_unit_test(test_grid_disks_match_oracle),
        cmocka_unit_test(test_grid_disk_statuses),
        cmocka_unit_test(test_grid_boundary_rect_matches_oracle),
        cmocka_unit_test(test_grid_boundary_circle_matches_oracle),
        cmocka_unit_test(test_grid_segment_matches_touched_cells_random),
        cmocka_unit_test(test_grid_segment_blocked_by_diagonal_corner),
        cmocka_unit_test(test_grid_segment_outside_and_edges),
        cmocka_unit_test(test_grid_segment_long_on_full_map),
        cmocka_unit_test(test_grid_segment_wide_grids_match_oracle),
        cmocka_unit_test(test_grid_span_limit),
        cmocka_unit_test(test_grid_layers_of_this_build),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
