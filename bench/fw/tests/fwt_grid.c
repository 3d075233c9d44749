/* Cortex-M4F port of the core grid tests: rasterisation against a per-cell oracle,
 * capacities, and the supercover segment query against an exact cell-touch oracle. */
#include <math.h>

#include <nspp/geom.h>
#include <nspp/grid.h>

#include "fw_test.h"

static nspp_grid g; /* 16 KiB at the default capacity: static, not on the stack */

static nspp_point P(int32_t x, int32_t y)
{
    nspp_point p = {x, y};
    return p;
}

static const nspp_rect world = {0, 0, 64, 48};

/* The layer the tests draw temporary shapes in: the dynamic one when this build has it
 * (NSPP_GRID_LAYERS 2, config.h defaults), else the static one (the firmware config). */
static const nspp_layer DRAW = NSPP_GRID_LAYERS > 1 ? NSPP_LAYER_DYNAMIC : NSPP_LAYER_STATIC;

static void test_grid_init_statuses(void)
{
    nspp_rect empty = {10, 0, 10, 5};
    FW_CHECK_STATUS(nspp_grid_init(&g, world, 0), NSPP_ERR_INVALID);
    FW_CHECK_STATUS(nspp_grid_init(&g, empty, 4), NSPP_ERR_INVALID);
    FW_CHECK_STATUS(nspp_grid_init(&g, world, 4), NSPP_OK);
    FW_CHECK_EQ(g.w, 16);
    FW_CHECK_EQ(g.h, 12);
    /* Exactly the capacity fits; one more row does not. */
    nspp_rect full = {0, 0, NSPP_GRID_MAX_CELLS / 32, 32};
    FW_CHECK_STATUS(nspp_grid_init(&g, full, 1), NSPP_OK);
    nspp_rect over = {0, 0, NSPP_GRID_MAX_CELLS / 32, 33};
    FW_CHECK_STATUS(nspp_grid_init(&g, over, 1), NSPP_ERR_CAPACITY);
}

static void test_grid_empty_is_free_outside_blocked(void)
{
    FW_CHECK_STATUS(nspp_grid_init(&g, world, 4), NSPP_OK);
    FW_CHECK(!nspp_grid_cell_blocked(&g, 0, 0));
    FW_CHECK(!nspp_grid_cell_blocked(&g, 15, 11));
    FW_CHECK(nspp_grid_cell_blocked(&g, -1, 0));
    FW_CHECK(nspp_grid_cell_blocked(&g, 16, 0));
    FW_CHECK(nspp_grid_cell_blocked(&g, 0, 12));
    FW_CHECK(nspp_grid_point_free(&g, P(10, 10)));
    FW_CHECK(!nspp_grid_point_free(&g, P(-1, 10)));
    FW_CHECK(nspp_grid_segment_free(&g, P(1, 1), P(63, 47)));
    int32_t cx, cy;
    nspp_grid_cell_of(&g, P(-1, 9), &cx, &cy);
    FW_CHECK_EQ(cx, -1);
    FW_CHECK_EQ(cy, 2);
    nspp_vec c = nspp_grid_cell_centre(&g, 2, 3);
    FW_CHECK_NEAR(c.x, 10.0f, 1e-6f);
    FW_CHECK_NEAR(c.y, 14.0f, 1e-6f);
}

/* A concave U, counter-clockwise. */
static const nspp_point u_shape[8] = {{8, 8}, {40, 8}, {40, 40}, {28, 40}, {28, 16}, {20, 16}, {20, 40}, {8, 40}};

static void test_grid_polygon_matches_cell_oracle(void)
{
    const float radii[3] = {0.0f, 3.0f, 6.5f};
    for (int k = 0; k < 3; k++) {
        FW_CHECK_STATUS(nspp_grid_init(&g, world, 4), NSPP_OK);
        FW_CHECK_STATUS(nspp_grid_add_polygon(&g, NSPP_LAYER_STATIC, u_shape, 8, radii[k]), NSPP_OK);
        for (int32_t cy = 0; cy < g.h; cy++) {
            for (int32_t cx = 0; cx < g.w; cx++) {
                nspp_vec c = nspp_grid_cell_centre(&g, cx, cy);
                float d = nspp_geom_dist_point_polygon(c, u_shape, 8);
                /* Skip centres within float noise of the dilated boundary. */
                if (fabsf(d - radii[k]) < 1e-3f)
                    continue;
                bool want = nspp_geom_point_in_polygon_f(u_shape, 8, c) == 1 || d < radii[k];
                FW_CHECK_EQ(nspp_grid_cell_blocked(&g, cx, cy), want);
            }
        }
    }
}

static void test_grid_disk_boundary_and_layers(void)
{
    nspp_vec c = {32.0f, 24.0f};
    FW_CHECK_STATUS(nspp_grid_init(&g, world, 4), NSPP_OK);
    FW_CHECK_STATUS(nspp_grid_add_disk(&g, DRAW, c, 9.0f), NSPP_OK);
    int blocked = 0;
    for (int32_t cy = 0; cy < g.h; cy++) {
        for (int32_t cx = 0; cx < g.w; cx++) {
            nspp_vec q = nspp_grid_cell_centre(&g, cx, cy);
            float d = sqrtf((q.x - c.x) * (q.x - c.x) + (q.y - c.y) * (q.y - c.y));
            if (fabsf(d - 9.0f) < 1e-3f)
                continue;
            FW_CHECK_EQ(nspp_grid_cell_blocked(&g, cx, cy), d < 9.0f);
            blocked += nspp_grid_cell_blocked(&g, cx, cy);
        }
    }
    FW_CHECK(blocked > 0);
    /* Clearing the dynamic layer frees it; the static layer is untouched (one layer:
     * clear it, then draw the boundary). */
#if NSPP_GRID_LAYERS > 1
    FW_CHECK_STATUS(nspp_grid_add_boundary_rect(&g, NSPP_LAYER_STATIC, world, 5.0f), NSPP_OK);
    nspp_grid_clear(&g, NSPP_LAYER_DYNAMIC);
#else
    nspp_grid_clear(&g, NSPP_LAYER_STATIC);
    FW_CHECK_STATUS(nspp_grid_add_boundary_rect(&g, NSPP_LAYER_STATIC, world, 5.0f), NSPP_OK);
#endif
    FW_CHECK(!nspp_grid_cell_blocked(&g, 8, 6));
    FW_CHECK(nspp_grid_cell_blocked(&g, 0, 5));  /* centre x = 2 < 5 */
    FW_CHECK(!nspp_grid_cell_blocked(&g, 1, 5)); /* centre x = 6 >= 5 */
    FW_CHECK(nspp_grid_cell_blocked(&g, 15, 5));
    nspp_vec bad = {NAN, 1.0f};
    FW_CHECK_STATUS(nspp_grid_add_disk(&g, DRAW, c, -1.0f), NSPP_ERR_INVALID);
    FW_CHECK_STATUS(nspp_grid_add_disk(&g, DRAW, bad, 1.0f), NSPP_ERR_INVALID);
    FW_CHECK_STATUS(nspp_grid_add_boundary_rect(&g, NSPP_LAYER_STATIC, world, -1.0f), NSPP_ERR_INVALID);
}

/* Exact oracle: the closed segment [a, b] touches the closed square of cell (cx, cy) when
 * the boxes overlap and the square's corners are not all strictly on one side. */
static bool touches(nspp_point a, nspp_point b, int32_t cx, int32_t cy)
{
    const int32_t x0 = world.x0 + cx * 4, y0 = world.y0 + cy * 4, x1 = x0 + 4, y1 = y0 + 4;
    const int32_t sx0 = a.x < b.x ? a.x : b.x, sx1 = a.x < b.x ? b.x : a.x;
    const int32_t sy0 = a.y < b.y ? a.y : b.y, sy1 = a.y < b.y ? b.y : a.y;
    if (sx1 < x0 || sx0 > x1 || sy1 < y0 || sy0 > y1)
        return false;
    int pos = 0, neg = 0;
    const nspp_point corner[4] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}};
    for (int i = 0; i < 4; i++) {
        int64_t o = nspp_geom_orient(a, b, corner[i]);
        pos += o > 0;
        neg += o < 0;
    }
    return !(pos == 4 || neg == 4);
}

static void test_grid_segment_free_matches_supercover_oracle(void)
{
    fw_rng r = {4242u};
    int n_free = 0, n_blocked = 0;
    for (int round = 0; round < 6; round++) {
        FW_CHECK_STATUS(nspp_grid_init(&g, world, 4), NSPP_OK);
        /* A few single blocked cells (a 0.5 px disk at a cell centre blocks that cell). */
        for (int k = 0; k < 10; k++) {
            nspp_vec c = nspp_grid_cell_centre(&g, fw_rand_range(&r, 0, 15), fw_rand_range(&r, 0, 11));
            FW_CHECK_STATUS(nspp_grid_add_disk(&g, NSPP_LAYER_STATIC, c, 0.5f), NSPP_OK);
        }
        for (int i = 0; i < 60; i++) {
            /* Endpoints on cell corners and lines half the time: the degenerate cases. */
            nspp_point a, b;
            if (i & 1) {
                a = P(4 * fw_rand_range(&r, 0, 16), 4 * fw_rand_range(&r, 0, 12));
                b = P(4 * fw_rand_range(&r, 0, 16), 4 * fw_rand_range(&r, 0, 12));
            } else {
                a = P(fw_rand_range(&r, 0, 63), fw_rand_range(&r, 0, 47));
                b = P(fw_rand_range(&r, 0, 63), fw_rand_range(&r, 0, 47));
            }
            bool want = true;
            for (int32_t cy = -1; cy <= 12 && want; cy++)
                for (int32_t cx = -1; cx <= 16 && want; cx++)
                    if (touches(a, b, cx, cy) && nspp_grid_cell_blocked(&g, cx, cy))
                        want = false;
            FW_CHECK_EQ(nspp_grid_segment_free(&g, a, b), want);
            FW_CHECK_EQ(nspp_grid_segment_free(&g, b, a), want);
            n_free += want;
            n_blocked += !want;
        }
    }
    /* The sample exercises both answers. */
    FW_CHECK(n_free > 20 && n_blocked > 20);
}

static void test_grid_segment_through_corner_touches_all(void)
{
    FW_CHECK_STATUS(nspp_grid_init(&g, world, 4), NSPP_OK);
    /* Block cell (2, 2) only; a diagonal through its corner (12, 12)... */
    FW_CHECK_STATUS(nspp_grid_add_disk(&g, NSPP_LAYER_STATIC, nspp_grid_cell_centre(&g, 2, 2), 0.5f), NSPP_OK);
    FW_CHECK(!nspp_grid_segment_free(&g, P(14, 10), P(10, 14)));  /* crosses corner (12, 12) */
    FW_CHECK(nspp_grid_segment_free(&g, P(13, 10), P(16, 13)));   /* stays right of cell (2, 2) */
    FW_CHECK(nspp_grid_segment_free(&g, P(12, 20), P(12, 30)));  /* on the line x = 12, below it */
    FW_CHECK(!nspp_grid_segment_free(&g, P(12, 0), P(12, 9)));    /* on x = 12, touching cell (2, 2) */
}

/* The span limit (NSPP_GRID_SPAN_LIMIT = 2^14 px): a grid exactly that wide or tall works
 * with the 32-bit walk; one px more takes the int64 walk (NSPP_GRID_WIDE 1, config.h
 * defaults: fwt_grid.elf) or is NSPP_ERR_RANGE with the grid untouched (NSPP_GRID_WIDE 0,
 * the firmware config: fwt_grid_fwcfg.elf). Both answer segment queries exactly. */
static void span_check(int32_t wpx, int32_t hpx, int32_t cell, bool fits)
{
    const nspp_rect r = {0, 0, wpx, hpx};
    g.w = -1;
    const nspp_status st = nspp_grid_init(&g, r, cell);
    if (!fits && !NSPP_GRID_WIDE) {
        FW_CHECK_STATUS(st, NSPP_ERR_RANGE);
        FW_CHECK_EQ(g.w, -1);
        return;
    }
    FW_CHECK_STATUS(st, NSPP_OK);
    /* One blocked cell in the middle: the long diagonal through it is blocked, the
     * segments along the far edges are free (one cell in from the border). */
    const nspp_vec mid = nspp_grid_cell_centre(&g, g.w / 2, g.h / 2);
    FW_CHECK_STATUS(nspp_grid_add_disk(&g, DRAW, mid, 0.5f), NSPP_OK);
    const int32_t X = g.w * cell, Y = g.h * cell;
    FW_CHECK(!nspp_grid_segment_free(&g, P(1, 1), P(X - 1, Y - 1)) ||
             !nspp_grid_segment_free(&g, P(1, Y - 1), P(X - 1, 1)));
    FW_CHECK(!nspp_grid_segment_free(&g, P(1, (int32_t)mid.y), P(X - 1, (int32_t)mid.y)));
    if (g.h >= 3) { /* a one-cell grid is all blocked */
        FW_CHECK(nspp_grid_segment_free(&g, P(X - 1, 1), P(1, 1)));
        FW_CHECK(nspp_grid_segment_free(&g, P(X - 1, Y - 1), P(1, Y - 1)));
    }
    FW_CHECK(!nspp_grid_segment_free(&g, P(1, 1), P(X, 1))); /* ends on the grid's edge */
}

/* The layers this build has (NSPP_GRID_LAYERS): with one, drawing in the dynamic layer is
 * NSPP_ERR_CAPACITY and writes nothing, and clearing it leaves the static layer alone;
 * with two, the dynamic layer blocks cells and its clear frees them. */
static void test_grid_layers_of_this_build(void)
{
    const nspp_vec c = {32.0f, 24.0f};
    const nspp_point tri[3] = {{8, 8}, {40, 8}, {8, 40}};
    const nspp_vec cc = {32.0f, 24.0f};
    FW_CHECK_STATUS(nspp_grid_init(&g, world, 4), NSPP_OK);
    FW_CHECK_EQ((int)(sizeof g.layer / sizeof g.layer[0]), NSPP_GRID_LAYERS);
#if NSPP_GRID_LAYERS == 1
    FW_CHECK_STATUS(nspp_grid_add_disk(&g, NSPP_LAYER_DYNAMIC, c, 9.0f), NSPP_ERR_CAPACITY);
    FW_CHECK_STATUS(nspp_grid_add_polygon(&g, NSPP_LAYER_DYNAMIC, tri, 3, 1.0f), NSPP_ERR_CAPACITY);
    FW_CHECK_STATUS(nspp_grid_add_boundary_rect(&g, NSPP_LAYER_DYNAMIC, world, 5.0f), NSPP_ERR_CAPACITY);
    FW_CHECK_STATUS(nspp_grid_add_boundary_circle(&g, NSPP_LAYER_DYNAMIC, cc, 20.0f, 5.0f), NSPP_ERR_CAPACITY);
    for (int32_t cy = 0; cy < g.h; cy++)
        for (int32_t cx = 0; cx < g.w; cx++)
            FW_CHECK(!nspp_grid_cell_blocked(&g, cx, cy));
    FW_CHECK_STATUS(nspp_grid_add_disk(&g, NSPP_LAYER_STATIC, c, 9.0f), NSPP_OK);
    nspp_grid_clear(&g, NSPP_LAYER_DYNAMIC);
    FW_CHECK(nspp_grid_cell_blocked(&g, 8, 6)); /* centre (34, 26): inside the disk */
    nspp_grid_clear(&g, NSPP_LAYER_STATIC);
    FW_CHECK(!nspp_grid_cell_blocked(&g, 8, 6));
#else
    FW_CHECK_STATUS(nspp_grid_add_polygon(&g, NSPP_LAYER_DYNAMIC, tri, 3, 1.0f), NSPP_OK);
    FW_CHECK_STATUS(nspp_grid_add_boundary_circle(&g, NSPP_LAYER_DYNAMIC, cc, 20.0f, 5.0f), NSPP_OK);
    FW_CHECK_STATUS(nspp_grid_add_disk(&g, NSPP_LAYER_DYNAMIC, c, 9.0f), NSPP_OK);
    FW_CHECK(nspp_grid_cell_blocked(&g, 8, 6));
    nspp_grid_clear(&g, NSPP_LAYER_DYNAMIC);
    for (int32_t cy = 0; cy < g.h; cy++)
        for (int32_t cx = 0; cx < g.w; cx++)
            FW_CHECK(!nspp_grid_cell_blocked(&g, cx, cy));
#endif
}

static void test_grid_span_limit(void)
{
    const int32_t L = NSPP_GRID_SPAN_LIMIT;
    span_check(L, 2048, 512, true);
    span_check(2048, L, 512, true);
    span_check(L + 1, 2048, 512, false); /* 33 cells of 512 px: 16 896 px */
    span_check(2048, L + 1, 512, false);
    span_check(L - 6, 2048, 1024, true); /* 16 cells: exactly L */
    span_check(10, 10, L + 1, false);    /* one cell larger than L */
}

int main(void)
{
    static const fw_test tests[] = {
        FW_TEST(test_grid_init_statuses),
        FW_TEST(test_grid_empty_is_free_outside_blocked),
        FW_TEST(test_grid_polygon_matches_cell_oracle),
        FW_TEST(test_grid_disk_boundary_and_layers),
        FW_TEST(test_grid_segment_free_matches_supercover_oracle),
        FW_TEST(test_grid_segment_through_corner_touches_all),
        FW_TEST(test_grid_span_limit),
        FW_TEST(test_grid_layers_of_this_build),
    };
    return fw_run("grid", tests, FW_COUNT(tests));
}
