/* Cortex-M4F port of the core planner tests on a small map: a plan goes around the
 * obstacle and a disk with the promised clearance (checked exactly, independently of
 * the grid), straight when nothing is in the way, and the statuses for a goal inside an
 * obstacle and a blocked corridor. The ~98 KiB planner (default capacities) is static. */
#include <math.h>

#include <nspp/geom.h>
#include <nspp/planner.h>

#include "fw_test.h"

static nspp_planner pl;
static nspp_path path;

/* 400 x 300 world, one 80 x 120 block in the middle. */
static const nspp_point block[4] = {{160, 90}, {240, 90}, {240, 210}, {160, 210}};
static const nspp_polygon obstacles[1] = {{block, 4}};
static const nspp_map map = {{0, 0, 400, 300}, NSPP_WORLD_RECT, obstacles, 1};

/* A wall across the world with a 60 px door at y 120 ... 180. */
static const nspp_point wall_lo[4] = {{190, 0}, {210, 0}, {210, 120}, {190, 120}};
static const nspp_point wall_hi[4] = {{190, 180}, {210, 180}, {210, 300}, {190, 300}};
static const nspp_polygon walls[2] = {{wall_lo, 4}, {wall_hi, 4}};
static const nspp_map door_map = {{0, 0, 400, 300}, NSPP_WORLD_RECT, walls, 2};

static nspp_point P(int32_t x, int32_t y)
{
    nspp_point p = {x, y};
    return p;
}

/* Exact clearance of the whole path from the polygons, the world edge and the disks. */
static void check_path(const nspp_map *m, const nspp_disk *disks, int n_disks, nspp_point s, nspp_point g,
                       float clear)
{
    FW_CHECK(path.n >= 2 && path.n <= NSPP_MAX_PATH);
    FW_CHECK(path.p[0].x == s.x && path.p[0].y == s.y);
    FW_CHECK(path.p[path.n - 1].x == g.x && path.p[path.n - 1].y == g.y);
    const float eps = 1e-2f;
    for (int i = 0; i + 1 < path.n; i++) {
        nspp_vec a = nspp_vec_of(path.p[i]), b = nspp_vec_of(path.p[i + 1]);
        /* Polygons: distance to every edge, and not inside. */
        for (int k = 0; k < m->n_obstacles; k++) {
            const nspp_polygon *o = &m->obstacles[k];
            FW_CHECK(nspp_geom_point_in_polygon_f(o->v, o->n, a) == 0);
            for (int j = 0; j < o->n; j++) {
                nspp_vec e0 = nspp_vec_of(o->v[j]), e1 = nspp_vec_of(o->v[(j + 1) % o->n]);
                FW_CHECK(nspp_geom_dist_segment_segment(a, b, e0, e1) >= clear - eps);
            }
        }
        /* The world is a convex rectangle: the endpoints decide. */
        FW_CHECK(a.x >= (float)m->bounds.x0 + clear - eps && a.x <= (float)m->bounds.x1 - clear + eps);
        FW_CHECK(a.y >= (float)m->bounds.y0 + clear - eps && a.y <= (float)m->bounds.y1 - clear + eps);
        /* Disks: distance from the centre to the segment. */
        for (int k = 0; k < n_disks; k++)
            FW_CHECK(nspp_geom_dist_point_segment(disks[k].c, a, b) >= disks[k].r + clear - eps);
    }
}

static nspp_planner_def small_def(void)
{
    nspp_planner_def d = nspp_planner_def_default();
    d.radius_px = 10.0f;
    d.margin_px = 2.0f;
    return d;
}

static void test_planner_straight_when_free(void)
{
    nspp_planner_def d = small_def();
    FW_CHECK_STATUS(nspp_planner_init(&pl, &d, &map), NSPP_OK);
    nspp_view v = {NULL, 0, NULL};
    FW_CHECK_STATUS(nspp_planner_plan(&pl, &v, P(40, 40), P(360, 40), &path), NSPP_OK);
    FW_CHECK_EQ(path.n, 2);
    FW_CHECK(nspp_planner_stats_get(&pl)->straight);
}

static void test_planner_goes_around_block_and_disk(void)
{
    nspp_planner_def d = small_def();
    FW_CHECK_STATUS(nspp_planner_init(&pl, &d, &map), NSPP_OK);
    nspp_view v = {NULL, 0, NULL};
    FW_CHECK_STATUS(nspp_planner_plan(&pl, &v, P(60, 150), P(340, 150), &path), NSPP_OK);
    FW_CHECK(path.n >= 3);
    check_path(&map, NULL, 0, P(60, 150), P(340, 150), 12.0f);
    /* A higher-priority robot parked above the block: the plan must keep off it too. */
    const nspp_disk disks[1] = {{{200.0f, 60.0f}, 10.0f}};
    nspp_view vd = {disks, 1, NULL};
    FW_CHECK_STATUS(nspp_planner_plan(&pl, &vd, P(60, 150), P(340, 150), &path), NSPP_OK);
    check_path(&map, disks, 1, P(60, 150), P(340, 150), 12.0f);
    const nspp_planner_stats *st = nspp_planner_stats_get(&pl);
    FW_CHECK(st->n_sites > st->n_static_sites);
    FW_CHECK(st->n_kept > 0);
    FW_CHECK(st->path_len_px <= st->route_len_px + 1e-3f);
}

static void test_planner_door_open_and_closed(void)
{
    nspp_planner_def d = small_def();
    FW_CHECK_STATUS(nspp_planner_init(&pl, &d, &door_map), NSPP_OK);
    nspp_view v = {NULL, 0, NULL};
    FW_CHECK_STATUS(nspp_planner_plan(&pl, &v, P(60, 60), P(340, 240), &path), NSPP_OK);
    check_path(&door_map, NULL, 0, P(60, 60), P(340, 240), 12.0f);
    /* A robot standing in the door closes it. */
    const nspp_disk plug[1] = {{{200.0f, 150.0f}, 10.0f}};
    nspp_view vp = {plug, 1, NULL};
    FW_CHECK_STATUS(nspp_planner_plan(&pl, &vp, P(60, 60), P(340, 240), &path), NSPP_ERR_NO_PATH);
    FW_CHECK_EQ(path.n, 0);
}

static void test_planner_invalid_goal_and_def(void)
{
    nspp_planner_def d = small_def();
    FW_CHECK_STATUS(nspp_planner_init(&pl, &d, &map), NSPP_OK);
    nspp_view v = {NULL, 0, NULL};
    FW_CHECK_STATUS(nspp_planner_plan(&pl, &v, P(60, 150), P(200, 150), &path), NSPP_ERR_INVALID);
    FW_CHECK_EQ(path.n, 0);
    FW_CHECK_STATUS(nspp_planner_plan(&pl, &v, P(60, 150), P(500, 150), &path), NSPP_ERR_INVALID);
    nspp_planner_def bad = small_def();
    bad.radius_px = 0.0f;
    FW_CHECK_STATUS(nspp_planner_init(&pl, &bad, &map), NSPP_ERR_INVALID);
}

int main(void)
{
    static const fw_test tests[] = {
        FW_TEST(test_planner_straight_when_free),
        FW_TEST(test_planner_goes_around_block_and_disk),
        FW_TEST(test_planner_door_open_and_closed),
        FW_TEST(test_planner_invalid_goal_and_def),
    };
    return fw_run("planner", tests, FW_COUNT(tests));
}
