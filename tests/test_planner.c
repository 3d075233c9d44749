#include "check.h"
#include <math.h>
#include <stdio.h>
#include <string.h>

#include <nspp/geom.h>
#include <nspp/gvd.h>
#include <nspp/planner.h>

#include "paper_maps.h" /* generated from maps/NAME.json (tools/gen_maps.c) */
#include "warehouse.h" /* tools/warehouse.h: the floors of tools/gen_warehouse.sh */

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

static nspp_planner planner, planner2;
/* The 2 000 px warehouse floor needs more than the config.h defaults: its test is built
 * only into test_planner_warehouse (the Makefile's WAREHOUSE_CAPS, docs/scale.md). */
#define WAREHOUSE_ROOM (NSPP_MAX_SITES >= 1024 && NSPP_GRID_MAX_CELLS >= 250000)
#if WAREHOUSE_ROOM
static wh_floor wh;
#endif

static const float CLEAR = 22.0f; /* radius 20 + margin 2 (defaults) */

/* ---------------------------------------------------------------- validity oracle */

/* Every segment sampled every 0.25 px: static clearance (exact distance) >= CLEAR and
 * disk distance >= r + CLEAR, except the escape on the first segment: for a disk the
 * start is inside, the distance to its centre never decreases; for a start already
 * closer than CLEAR to a static obstacle, the first segment gets no closer than it. */
static void assert_path_valid(const nspp_map *m, const nspp_disk *d, int nd, nspp_point start, nspp_point goal,
                              const nspp_path *path)
{
    assert_true(path->n >= 2);
    assert_int_equal(path->p[0].x, start.x);
    assert_int_equal(path->p[0].y, start.y);
    assert_int_equal(path->p[path->n - 1].x, goal.x);
    assert_int_equal(path->p[path->n - 1].y, goal.y);
    const double start_clear = nspp_gvd_static_clearance(m, nspp_vec_of(start));
    for (int i = 0; i + 1 < path->n; i++) {
        nspp_point a = path->p[i], b = path->p[i + 1];
        double len = hypot((double)(b.x - a.x), (double)(b.y - a.y));
        int steps = (int)(len * 4) + 1;
        double need = CLEAR - 1e-3;
        if (i == 0 && start_clear < CLEAR)
            need = start_clear - 1e-3;
        double prev_dc[NSPP_MAX_DISKS];
        for (int k = 0; k <= steps; k++) {
            double t = (double)k / steps;
            nspp_vec p = {(float)(a.x + t * (b.x - a.x)), (float)(a.y + t * (b.y - a.y))};
            double c = nspp_gvd_static_clearance(m, p);
            if (c < need)
                fail_msg("segment %d (%d,%d)-(%d,%d) static clearance %.3f at t=%.3f", i, a.x, a.y, b.x, b.y, c, t);
            for (int j = 0; j < nd; j++) {
                double dc = hypot((double)p.x - d[j].c.x, (double)p.y - d[j].c.y);
                double R = d[j].r + CLEAR;
                double dstart = hypot((double)start.x - d[j].c.x, (double)start.y - d[j].c.y);
                if (i == 0 && dstart < R) {
                    if (k > 0 && dc < prev_dc[j] - 1e-3)
                        fail_msg("escape segment approaches disk %d", j);
                } else if (dc < R - 1e-3) {
                    fail_msg("segment %d (%d,%d)-(%d,%d) enters disk %d (%.3f < %.3f)", i, a.x, a.y, b.x, b.y, j, dc, R);
                }
                prev_dc[j] = dc;
            }
        }
    }
}

#if NSPP_ROADMAP_MAX_NODES > 0
/* A spliced plan (docs/scale.md#the-static-roadmap): the whole path keeps the static
 * clearance; the disks are kept clear on the local part, the segments that start inside
 * the window (`w`, the planner's wbox); beyond it only the static layer counts. */
static void assert_spliced_valid(const nspp_map *m, const nspp_disk *d, int nd, nspp_point start, nspp_point goal,
                                 const nspp_path *path, nspp_rect w)
{
    assert_path_valid(m, NULL, 0, start, goal, path);
    int k = 0;
    while (k < path->n && path->p[k].x >= w.x0 && path->p[k].x <= w.x1 && path->p[k].y >= w.y0 &&
           path->p[k].y <= w.y1)
        k++;
    assert_true(k >= 1);
    nspp_path local = *path;
    local.n = k + 1 < path->n ? k + 1 : path->n;
    if (k < path->n) { /* the segment leaving the window: its part inside it */
        const nspp_point a = local.p[k - 1], b = local.p[k];
        double t = 1.0;
        const double dx = b.x - a.x, dy = b.y - a.y;
        if (b.x > w.x1)
            t = fmin(t, (w.x1 - a.x) / dx);
        if (b.x < w.x0)
            t = fmin(t, (w.x0 - a.x) / dx);
        if (b.y > w.y1)
            t = fmin(t, (w.y1 - a.y) / dy);
        if (b.y < w.y0)
            t = fmin(t, (w.y0 - a.y) / dy);
        /* rounded as the planner's own test of that part (clip_to_box) */
        local.p[k] = (nspp_point){(int32_t)lround(a.x + t * dx), (int32_t)lround(a.y + t * dy)};
    }
    const nspp_point end = local.p[local.n - 1];
    assert_path_valid(m, d, nd, start, end, &local);
}
#endif

static double path_len(const nspp_path *p)
{
    double s = 0;
    for (int i = 0; i + 1 < p->n; i++)
        s += hypot((double)(p->p[i + 1].x - p->p[i].x), (double)(p->p[i + 1].y - p->p[i].y));
    return s;
}

/* ---------------------------------------------------------------- shortest-path oracle */

/* Visibility graph over the dilated obstacles: convex corners sampled on their rounded
 * arc (<= 15 degree steps, radius chosen so the chords keep CLEAR), concave corners at
 * the mitre point, disks as circumscribed 36-gons; segments checked exactly
 * (nspp_gvd_segment_static_clearance and point-segment distance). The result is the
 * exact shortest path up to the arc sampling (well under 0.5 % here). */
#define OR_MAX 1200
static nspp_vec or_pt[OR_MAX];
static double or_dist[OR_MAX];
static int or_done[OR_MAX];

static int or_free(const nspp_map *m, const nspp_disk *d, int nd, nspp_vec a, nspp_vec b)
{
    if (nspp_gvd_segment_static_clearance(m, a, b) < CLEAR - 1e-3f)
        return 0;
    for (int j = 0; j < nd; j++)
        if (nspp_geom_dist_point_segment(d[j].c, a, b) < d[j].r + CLEAR - 1e-3f)
            return 0;
    return 1;
}

static int or_add(int n, double x, double y)
{
    if (n < OR_MAX) {
        or_pt[n].x = (float)x;
        or_pt[n].y = (float)y;
        n++;
    }
    return n;
}

static double oracle_shortest(const nspp_map *m, const nspp_disk *d, int nd, nspp_point s, nspp_point g)
{
    int n = 0;
    n = or_add(n, s.x, s.y);
    n = or_add(n, g.x, g.y);
    for (int i = 0; i < m->n_obstacles; i++) {
        const nspp_point *v = m->obstacles[i].v;
        const int k = m->obstacles[i].n;
        double sgn = nspp_geom_polygon_area(v, k) > 0 ? 1 : -1;
        for (int j = 0; j < k; j++) {
            nspp_point p = v[(j + k - 1) % k], c = v[j], q = v[(j + 1) % k];
            double e1x = c.x - p.x, e1y = c.y - p.y, e2x = q.x - c.x, e2y = q.y - c.y;
            double l1 = hypot(e1x, e1y), l2 = hypot(e2x, e2y);
            e1x /= l1; e1y /= l1; e2x /= l2; e2y /= l2;
            double a1 = atan2(-sgn * e1x, sgn * e1y), a2 = atan2(-sgn * e2x, sgn * e2y); /* outward normals */
            double turn = sgn * (e1x * e2y - e1y * e2x);
            if (turn > 0) {
                double span = a2 - a1;
                while (span < 0) span += 2 * M_PI;
                while (span > 2 * M_PI) span -= 2 * M_PI;
                int parts = (int)ceil(span / (15.0 * M_PI / 180)) ;
                if (parts < 1) parts = 1;
                double step = span / parts;
                double rr = CLEAR / cos(step / 2) + 0.3;
                for (int t = 0; t <= parts; t++)
                    n = or_add(n, c.x + rr * cos(a1 + t * step), c.y + rr * sin(a1 + t * step));
            } else {
                double bx = cos(a1) + cos(a2), by = sin(a1) + sin(a2), bl = hypot(bx, by);
                if (bl < 1e-9) continue;
                double ch = (cos(a1) * bx + sin(a1) * by) / bl;
                n = or_add(n, c.x + (CLEAR + 0.3) / ch * bx / bl, c.y + (CLEAR + 0.3) / ch * by / bl);
            }
        }
    }
    for (int j = 0; j < nd; j++) {
        double rr = (d[j].r + CLEAR) / cos(M_PI / 36) + 0.3;
        for (int t = 0; t < 36; t++)
            n = or_add(n, d[j].c.x + rr * cos(2 * M_PI * t / 36), d[j].c.y + rr * sin(2 * M_PI * t / 36));
    }
    assert_true(n < OR_MAX);
    for (int i = 0; i < n; i++) {
        or_dist[i] = INFINITY;
        or_done[i] = 0;
    }
    or_dist[0] = 0;
    for (;;) {
        int u = -1;
        for (int i = 0; i < n; i++)
            if (!or_done[i] && (u < 0 || or_dist[i] < or_dist[u]))
                u = i;
        if (u < 0 || isinf(or_dist[u]))
            break;
        or_done[u] = 1;
        if (u == 1)
            break;
        for (int v = 0; v < n; v++) {
            if (or_done[v])
                continue;
            double w = hypot((double)or_pt[u].x - or_pt[v].x, (double)or_pt[u].y - or_pt[v].y);
            if (or_dist[u] + w >= or_dist[v])
                continue;
            if (or_free(m, d, nd, or_pt[u], or_pt[v]))
                or_dist[v] = or_dist[u] + w;
        }
    }
    return or_dist[1];
}

/* ---------------------------------------------------------------- helpers */

static nspp_point P(int x, int y)
{
    nspp_point p = {x, y};
    return p;
}

static void init_planner(nspp_planner *p, const nspp_map *m)
{
    nspp_planner_def def = nspp_planner_def_default();
    assert_int_equal(nspp_planner_init(p, &def, m), NSPP_OK);
}

static const nspp_point concave_u[] = {{300, 300}, {580, 300}, {580, 600}, {500, 600}, {500, 380},
                                       {380, 380}, {380, 600}, {300, 600}};
static const nspp_point tri_pts[] = {{200, 600}, {320, 700}, {150, 760}};
static const nspp_polygon mixed[] = {{concave_u, 8}, {tri_pts, 3}};

/* ---------------------------------------------------------------- tests */

static void test_planner_paper_maps_valid_and_near_shortest(void **state)
{
    (void)state;
    double worst = 0;
    for (int s = 0; s < PM_N_SCENARIOS; s++) {
        const pm_scenario *sc = &pm_scenarios[s];
        nspp_map m = pm_map(sc);
        init_planner(&planner, &m);
        double ratio_max = 0, ratio_sum = 0;
        for (int l = 0; l < sc->n_legs; l++) {
            for (int dir = 0; dir < (CHECK_ON_TARGET ? 1 : 2); dir++) { /* emulated target: one way */
                nspp_point a = sc->leg[l][dir], b = sc->leg[l][1 - dir];
                nspp_view view = {NULL, 0, NULL};
                nspp_path path;
                nspp_status st = nspp_planner_plan(&planner, &view, a, b, &path);
                if (st != NSPP_OK)
                    fail_msg("%s leg %d: %s", sc->name, l, nspp_status_str(st));
                assert_path_valid(&m, NULL, 0, a, b, &path);
                double best = oracle_shortest(&m, NULL, 0, a, b);
                double r = path_len(&path) / best;
                if (r > 1.08)
                    printf("    %s (%d,%d)->(%d,%d): %.1f vs %.1f (ratio %.3f)\n", sc->name, a.x, a.y, b.x, b.y,
                           path_len(&path), best, r);
                ratio_max = r > ratio_max ? r : ratio_max;
                ratio_sum += r;
            }
        }
        printf("  %-7s ratio to shortest: mean %.4f  max %.4f  (%d plans)\n", sc->name,
               ratio_sum / (2 * sc->n_legs), ratio_max, 2 * sc->n_legs);
        worst = ratio_max > worst ? ratio_max : worst;
    }
    assert_true(worst <= 1.10);
}

/* A straight corridor W px wide between two walls, the only way from start to goal
 * (docs/planner.md#narrow-corridors). With the static sites half the clearance out
 * (site_offset_px 11, docs/paper.md#site-offset) the diagram stays on the corridor's
 * centre line: with extra corners every 20 px every width from 60 px (4 px cells; the
 * grid opens from 2 (r + m) + (1 + sqrt 2) cell = 53.7 px) is planned through, 67 px at
 * the default spacing of one diameter; on the dilated outline (the default) the first
 * widths are 72 and 81 px. Narrower than the robot plus margin (44 px) is never
 * planned, and every path keeps the exact clearance. */
static void test_planner_narrow_corridor(void **state)
{
    (void)state;
    static const float spacing[2] = {20.0f, 0.0f};
    static const int first_ok[2][2] = {{60, 72}, {67, 81}}; /* [spacing][dilated outline] */
    for (int si = 0; si < 2; si++) {
        int first[2] = {0, 0};
        /* Without NSPP_PLANNER_SITE_OFFSET (the firmware image) only the dilated outline. */
        for (int dil = NSPP_PLANNER_SITE_OFFSET ? 0 : 1; dil < 2; dil++) {
            for (int W = 40; W <= 90; W++) {
                const nspp_point top[4] = {{40, 150}, {700, 150}, {700, 190}, {40, 190}};
                const nspp_point bot[4] = {{150, 190 + W}, {760, 190 + W}, {760, 230 + W}, {150, 230 + W}};
                const nspp_polygon ob[2] = {{top, 4}, {bot, 4}};
                const nspp_map m = {{0, 0, 800, 470}, NSPP_WORLD_RECT, ob, 2};
                nspp_planner_def def = nspp_planner_def_default();
                def.edge_spacing_px = spacing[si];
                def.site_offset_px = dil ? 0.0f : 0.5f * CLEAR;
                assert_int_equal(nspp_planner_init(&planner, &def, &m), NSPP_OK);
                const nspp_view view = {NULL, 0, NULL};
                const nspp_point a = {60, 60}, b = {740, 400};
                nspp_path path;
                const nspp_status st = nspp_planner_plan(&planner, &view, a, b, &path);
                if (st == NSPP_OK) {
                    assert_true(W >= 2 * (int)CLEAR);
                    assert_path_valid(&m, NULL, 0, a, b, &path);
                    first[dil] = first[dil] ? first[dil] : W;
                } else {
                    assert_int_equal(st, NSPP_ERR_NO_PATH);
                    if (W >= first_ok[si][dil])
                        fail_msg("spacing %.0f px, %s: corridor %d px not planned through", spacing[si],
                                 dil ? "dilated outline" : "half the clearance out", W);
                }
            }
            assert_int_equal(first[dil], first_ok[si][dil]);
        }
        printf("  corridor, extra corners every %.0f px: first planned %d px (sites on the dilated outline: %d px)\n",
               spacing[si] > 0.0f ? spacing[si] : 40.0f, first[0], first[1]);
    }
}

/* The robot at the mouth of a 70 px corridor, just past the end of the wall it drove
 * along (traced on an imported floor, docs/paper.md#own-site-retry): with the static
 * sites half the clearance out (site_offset_px 11), the robot's own site makes its
 * cell's edges bisectors between the robot and the far wall's row of sites, in blocked
 * cells, and the wall's end
 * hides the corridor's navigation points: no route with the own site. The plan without
 * it finds the way through, valid against the exact clearance. */
static void test_planner_regress_own_site_at_corridor_mouth(void **state)
{
    (void)state;
#if NSPP_PLANNER_SITE_OFFSET
    const int W = 70;
    const nspp_point top[4] = {{40, 150}, {700, 150}, {700, 190}, {40, 190}};
    const nspp_point bot[4] = {{150, 190 + W}, {760, 190 + W}, {760, 230 + W}, {150, 230 + W}};
    const nspp_polygon ob[2] = {{top, 4}, {bot, 4}};
    const nspp_map m = {{0, 0, 800, 470}, NSPP_WORLD_RECT, ob, 2};
    nspp_planner_def def = nspp_planner_def_default();
    def.site_offset_px = 0.5f * CLEAR;
    assert_int_equal(nspp_planner_init(&planner, &def, &m), NSPP_OK);
    const nspp_view view = {NULL, 0, NULL};
    const nspp_point b = {60, 400};
    int retried = 0;
    for (int dx = 8; dx <= 20; dx++)
        for (int dy = 20; dy <= 26; dy++) {
            const nspp_point a = {700 + dx, 190 + dy};
            nspp_path path;
            assert_int_equal(nspp_planner_plan(&planner, &view, a, b, &path), NSPP_OK);
            assert_path_valid(&m, NULL, 0, a, b, &path);
            retried += planner.stats.own_site_retry;
        }
    assert_true(retried > 0);
    /* Without the own site from the start: planned at once, no retry. */
    def.own_site = false;
    assert_int_equal(nspp_planner_init(&planner, &def, &m), NSPP_OK);
    for (int dx = 8; dx <= 20; dx++) {
        const nspp_point a = {700 + dx, 212};
        nspp_path path;
        assert_int_equal(nspp_planner_plan(&planner, &view, a, b, &path), NSPP_OK);
        assert_false(planner.stats.own_site_retry);
    }
#else
    skip();
#endif
}

/* Random starts and goals with random disks in view, on every paper map and a map
 * with a concave U and a triangle. */
static void test_planner_random_views_valid_and_bounded_ratio(void **state)
{
    (void)state;
    uint32_t seed = 2024u;
    double worst = 0, sum = 0;
    int plans = 0, no_path = 0, no_path_disagree = 0;
    for (int s = 0; s <= PM_N_SCENARIOS; s++) {
        nspp_map m = s < PM_N_SCENARIOS ? pm_map(&pm_scenarios[s])
                                        : (nspp_map){{0, 0, 880, 880}, NSPP_WORLD_RECT, mixed, 2};
        init_planner(&planner, &m);
        for (int trial = 0; trial < (CHECK_ON_TARGET ? 4 : 12); trial++) { /* emulated target: 4 */
            nspp_disk disks[3];
            int nd = trial % 4;
            for (int j = 0; j < nd; j++) {
                for (;;) {
                    seed = seed * 1664525u + 1013904223u;
                    disks[j].c.x = (float)(60 + (seed >> 8) % 760);
                    seed = seed * 1664525u + 1013904223u;
                    disks[j].c.y = (float)(60 + (seed >> 8) % 760);
                    disks[j].r = 20.0f;
                    if (nspp_gvd_static_clearance(&m, disks[j].c) > 20.0f)
                        break;
                }
            }
            nspp_point ends[2];
            for (int e = 0; e < 2; e++) {
                for (;;) {
                    seed = seed * 1664525u + 1013904223u;
                    ends[e].x = 30 + (int)((seed >> 8) % 820);
                    seed = seed * 1664525u + 1013904223u;
                    ends[e].y = 30 + (int)((seed >> 8) % 820);
                    int ok = nspp_gvd_static_clearance(&m, nspp_vec_of(ends[e])) >= CLEAR;
                    for (int j = 0; j < nd; j++)
                        if (hypot(ends[e].x - disks[j].c.x, ends[e].y - disks[j].c.y) < disks[j].r + CLEAR + 1)
                            ok = 0;
                    if (ok)
                        break;
                }
            }
            nspp_view view = {disks, nd, NULL};
            nspp_path path;
            nspp_status st = nspp_planner_plan(&planner, &view, ends[0], ends[1], &path);
            double best = oracle_shortest(&m, disks, nd, ends[0], ends[1]);
            if (st == NSPP_ERR_NO_PATH) {
                /* Acceptable where the exact oracle agrees (a disk closes the passage);
                 * otherwise counted: only a passage within the grid's half-diagonal
                 * slack may be lost. */
                no_path++;
                if (!isinf(best)) {
                    no_path_disagree++;
                    printf("    no path but oracle %.1f: map %d (%d,%d)->(%d,%d)\n", best, s, ends[0].x, ends[0].y,
                           ends[1].x, ends[1].y);
                }
                assert_int_equal(path.n, 0);
                continue;
            }
            if (st != NSPP_OK)
                fail_msg("map %d trial %d: %s", s, trial, nspp_status_str(st));
            assert_path_valid(&m, disks, nd, ends[0], ends[1], &path);
            assert_false(isinf(best));
            double r = path_len(&path) / best;
            if (r > 1.25) {
                for (int j = 0; j < nd; j++)
                    printf("    disk %.0f,%.0f,%.0f\n", disks[j].c.x, disks[j].c.y, disks[j].r);
                fail_msg("map %d trial %d: ratio %.3f (%d,%d)->(%d,%d)", s, trial, r, ends[0].x, ends[0].y, ends[1].x,
                         ends[1].y);
            }
            worst = r > worst ? r : worst;
            sum += r;
            plans++;
        }
    }
    printf("  random views: ratio mean %.4f  max %.4f  (%d plans, %d no-path, %d of them with an oracle path)\n",
           sum / plans, worst, plans, no_path, no_path_disagree);
    assert_true(no_path_disagree <= 1);
}

static void test_planner_concave_map_ratio(void **state)
{
    (void)state;
    nspp_map m = {{0, 0, 880, 880}, NSPP_WORLD_RECT, mixed, 2};
    init_planner(&planner, &m);
    /* Into the U's pocket and out around it. */
    const nspp_point legs[3][2] = {{{440, 560}, {440, 100}}, {{440, 560}, {800, 800}}, {{100, 800}, {700, 200}}};
    double worst = 0;
    for (int l = 0; l < 3; l++) {
        nspp_view view = {NULL, 0, NULL};
        nspp_path path;
        assert_int_equal(nspp_planner_plan(&planner, &view, legs[l][0], legs[l][1], &path), NSPP_OK);
        assert_path_valid(&m, NULL, 0, legs[l][0], legs[l][1], &path);
        double r = path_len(&path) / oracle_shortest(&m, NULL, 0, legs[l][0], legs[l][1]);
        worst = r > worst ? r : worst;
    }
    printf("  concave U: ratio max %.4f\n", worst);
    assert_true(worst <= 1.10);
}

static void test_planner_priority_view(void **state)
{
    (void)state;
    nspp_map m = pm_map(&pm_scenarios[0]);
    init_planner(&planner, &m);
    /* Robot 1 crosses robot 2's straight line; robot 2 plans around robot 1's disk. */
    nspp_point s1 = P(440, 100), g1 = P(440, 800);
    nspp_point s2 = P(100, 150), g2 = P(800, 150);
    nspp_disk robots[2] = {{{440.0f, 150.0f}, 20.0f}, {{100.0f, 150.0f}, 20.0f}};
    /* Robot 1's view: no higher robots. Planning with robot 2 elsewhere or absent gives
     * the same path, because lower robots are never in the view. */
    nspp_view v1 = {NULL, 0, NULL};
    nspp_path p1a, p1b, p2;
    assert_int_equal(nspp_planner_plan(&planner, &v1, s1, g1, &p1a), NSPP_OK);
    robots[1].c.x = 300.0f;
    assert_int_equal(nspp_planner_plan(&planner, &v1, s1, g1, &p1b), NSPP_OK);
    assert_int_equal(p1a.n, p1b.n);
    assert_memory_equal(p1a.p, p1b.p, sizeof(nspp_point) * (size_t)p1a.n);
    /* Robot 2 sees robot 1 (index 0 only). */
    nspp_view v2 = {robots, 1, NULL};
    assert_int_equal(nspp_planner_plan(&planner, &v2, s2, g2, &p2), NSPP_OK);
    assert_path_valid(&m, robots, 1, s2, g2, &p2);
    assert_true(p2.n >= 3); /* the straight line is blocked by robot 1 */
    assert_false(nspp_planner_stats_get(&planner)->straight);
}

static void test_planner_statuses(void **state)
{
    (void)state;
    /* A wall with one door at x 400 .. 480. */
    static const nspp_point wl[] = {{0, 400}, {400, 400}, {400, 440}, {0, 440}};
    static const nspp_point wr[] = {{480, 400}, {880, 400}, {880, 440}, {480, 440}};
    static const nspp_polygon walls[] = {{wl, 4}, {wr, 4}};
    nspp_map m = {{0, 0, 880, 880}, NSPP_WORLD_RECT, walls, 2};
    init_planner(&planner, &m);
    nspp_view empty = {NULL, 0, NULL};
    nspp_path path;
    nspp_point s = P(200, 200), g = P(200, 700);
    /* Free door: a path through it. */
    assert_int_equal(nspp_planner_plan(&planner, &empty, s, g, &path), NSPP_OK);
    assert_path_valid(&m, NULL, 0, s, g, &path);
    /* Target inside an obstacle, within its margin, outside the world. */
    assert_int_equal(nspp_planner_plan(&planner, &empty, s, P(200, 420), &path), NSPP_ERR_INVALID);
    assert_int_equal(path.n, 0);
    assert_int_equal(nspp_planner_plan(&planner, &empty, s, P(200, 455), &path), NSPP_ERR_INVALID);
    assert_int_equal(nspp_planner_plan(&planner, &empty, s, P(900, 200), &path), NSPP_ERR_INVALID);
    assert_int_equal(nspp_planner_plan(&planner, &empty, s, P(10, 200), &path), NSPP_ERR_INVALID);
    assert_int_equal(nspp_planner_plan(&planner, &empty, P(-5, 200), g, &path), NSPP_ERR_INVALID);
    /* A higher-priority robot in the door: no route in this view. */
    nspp_disk door = {{440.0f, 420.0f}, 20.0f};
    nspp_view blocked = {&door, 1, NULL};
    path.n = 5;
    assert_int_equal(nspp_planner_plan(&planner, &blocked, s, g, &path), NSPP_ERR_NO_PATH);
    assert_int_equal(path.n, 0);
    /* A robot on the target: no route either. */
    nspp_disk on_goal = {{200.0f, 690.0f}, 20.0f};
    nspp_view v = {&on_goal, 1, NULL};
    assert_int_equal(nspp_planner_plan(&planner, &v, s, g, &path), NSPP_ERR_NO_PATH);
    /* Too many disks; too many sites. */
    static nspp_disk many[NSPP_MAX_DISKS + 1];
    for (int k = 0; k <= NSPP_MAX_DISKS; k++) {
        many[k].c.x = 100.0f + 15.0f * (float)(k % 40);
        many[k].c.y = 800.0f;
        many[k].r = 1.0f;
    }
    nspp_view vm = {many, NSPP_MAX_DISKS + 1, NULL};
    assert_int_equal(nspp_planner_plan(&planner, &vm, s, P(800, 100), &path), NSPP_ERR_CAPACITY);
#if NSPP_CAPACITY_INFO /* compiled out at the firmware capacities */
    assert_int_equal(nspp_planner_capacity(&planner)->limit, NSPP_LIMIT_DISKS);
    assert_string_equal(nspp_limit_name(nspp_planner_capacity(&planner)->limit), "NSPP_MAX_DISKS");
    assert_int_equal(nspp_planner_capacity(&planner)->needed, NSPP_MAX_DISKS + 1);
#endif
    assert_int_equal(nspp_limit_value(NSPP_LIMIT_DISKS), NSPP_MAX_DISKS);
    nspp_planner_def def = nspp_planner_def_default();
    def.disk_sites = NSPP_MAX_SITES / NSPP_MAX_DISKS + 8;
    assert_int_equal(nspp_planner_init(&planner2, &def, &m), NSPP_OK);
    vm.n_disks = NSPP_MAX_DISKS;
    assert_int_equal(nspp_planner_plan(&planner2, &vm, s, g, &path), NSPP_ERR_CAPACITY);
    assert_int_equal(path.n, 0);
#if NSPP_CAPACITY_INFO
    /* The error names the limit and the count the view needed: every site it placed. */
    const nspp_capacity_info *ci = nspp_planner_capacity(&planner2);
    assert_int_equal(ci->limit, NSPP_LIMIT_SITES);
    assert_string_equal(nspp_limit_what(ci->limit), "sites");
    assert_string_equal(nspp_limit_name(ci->limit), "NSPP_MAX_SITES");
    assert_int_equal(nspp_limit_value(ci->limit), NSPP_MAX_SITES);
    assert_true(ci->needed > NSPP_MAX_SITES);
    assert_false(ci->at_least);
    int placed = 0;
    static nspp_point all[NSPP_MAX_DISKS * (NSPP_MAX_SITES / NSPP_MAX_DISKS + 8)];
    assert_int_equal(nspp_gvd_sites_disks(many, NSPP_MAX_DISKS, CLEAR, def.disk_sites, m.bounds, all,
                                          (int)(sizeof all / sizeof all[0]), &placed), NSPP_OK);
    assert_int_equal(ci->needed, (long)nspp_planner_stats_get(&planner2)->n_static_sites + placed + 1);
#endif
}

static void test_planner_escape_from_inside_a_disk(void **state)
{
    (void)state;
    nspp_map m = pm_map(&pm_scenarios[1]);
    init_planner(&planner, &m);
    /* Robot 1 came within 30 px of us (dilated radius 42), between us and the goal. */
    nspp_point s = P(300, 120), g = P(300, 820);
    nspp_disk close = {{300.0f, 150.0f}, 20.0f};
    nspp_view v = {&close, 1, NULL};
    nspp_path path;
    assert_int_equal(nspp_planner_plan(&planner, &v, s, g, &path), NSPP_OK);
    assert_true(nspp_planner_stats_get(&planner)->escape);
    assert_path_valid(&m, &close, 1, s, g, &path);
    /* Pushed into an obstacle's margin too: 21 px above a box's top (y 220, margin 22),
     * robot 1 up-left at 41.7 px (dilated radius 42). */
    nspp_point s2 = P(180, 199);
    nspp_disk close2 = {{150.0f, 170.0f}, 20.0f};
    nspp_view v2 = {&close2, 1, NULL};
    assert_int_equal(nspp_planner_plan(&planner, &v2, s2, g, &path), NSPP_OK);
    assert_path_valid(&m, &close2, 1, s2, g, &path);
    /* The literal paper has no escape. */
    nspp_planner_def def = nspp_planner_def_default();
    def.paper_strict = true;
    assert_int_equal(nspp_planner_init(&planner2, &def, &m), NSPP_OK);
    assert_int_equal(nspp_planner_plan(&planner2, &v, s, g, &path), NSPP_ERR_NO_PATH);
}

static void test_planner_tight_path_start_in_grid_slack(void **state)
{
    (void)state;
    /* Follow a planned path point by point: each intermediate point hugs a corner at
     * exactly CLEAR (its cell may be blocked in the grid); replanning from there works. */
    nspp_map m = pm_map(&pm_scenarios[4]);
    init_planner(&planner, &m);
    nspp_view v = {NULL, 0, NULL};
    nspp_path path, again;
    nspp_point s = P(80, 80), g = P(800, 800);
    assert_int_equal(nspp_planner_plan(&planner, &v, s, g, &path), NSPP_OK);
    for (int i = 1; i + 1 < path.n; i++) {
        nspp_status st = nspp_planner_plan(&planner, &v, path.p[i], g, &again);
        if (st != NSPP_OK)
            fail_msg("replan from waypoint %d (%d,%d): %s", i, path.p[i].x, path.p[i].y, nspp_status_str(st));
        assert_path_valid(&m, NULL, 0, path.p[i], g, &again);
    }
}

static void test_planner_deterministic_and_hysteresis(void **state)
{
    (void)state;
    /* Mirror-symmetric map: one box on the axis, start and goal on it. */
    static const nspp_point box[] = {{390, 390}, {490, 390}, {490, 490}, {390, 490}};
    static const nspp_polygon one[] = {{box, 4}};
    nspp_map m = {{0, 0, 880, 880}, NSPP_WORLD_RECT, one, 1};
    init_planner(&planner, &m);
    nspp_view v = {NULL, 0, NULL};
    nspp_path a, b, c;
    nspp_point s = P(440, 100), g = P(440, 780);
    assert_int_equal(nspp_planner_plan(&planner, &v, s, g, &a), NSPP_OK);
    assert_int_equal(nspp_planner_plan(&planner, &v, s, g, &b), NSPP_OK);
    assert_int_equal(a.n, b.n);
    assert_memory_equal(a.p, b.p, sizeof(nspp_point) * (size_t)a.n);
    /* The mirror image of the plan is as long: given as prev, it is kept. */
    nspp_path mirror = a;
    for (int i = 0; i < mirror.n; i++)
        mirror.p[i].x = 880 - mirror.p[i].x;
    assert_true(mirror.p[1].x != a.p[1].x);
    nspp_view vp = {NULL, 0, &mirror};
    assert_int_equal(nspp_planner_plan(&planner, &vp, s, g, &c), NSPP_OK);
    assert_true(nspp_planner_stats_get(&planner)->kept_prev);
    assert_int_equal(c.p[1].x, mirror.p[1].x);
    assert_path_valid(&m, NULL, 0, s, g, &c);
    /* A much longer previous path is dropped. */
    nspp_path detour = {{{440, 100}, {100, 100}, {100, 780}, {440, 780}}, 4};
    nspp_view vd = {NULL, 0, &detour};
    assert_int_equal(nspp_planner_plan(&planner, &vd, s, g, &c), NSPP_OK);
    assert_false(nspp_planner_stats_get(&planner)->kept_prev);
    assert_int_equal(c.n, a.n);
    /* A previous path now blocked by a disk is dropped too. */
    nspp_disk blocker = {{(float)mirror.p[1].x, (float)mirror.p[1].y}, 20.0f};
    nspp_view vb = {&blocker, 1, &mirror};
    assert_int_equal(nspp_planner_plan(&planner, &vb, s, g, &c), NSPP_OK);
    assert_false(nspp_planner_stats_get(&planner)->kept_prev);
    assert_path_valid(&m, &blocker, 1, s, g, &c);
}

static void test_planner_straight_segment_first(void **state)
{
    (void)state;
    nspp_map m = pm_map(&pm_scenarios[0]);
    init_planner(&planner, &m);
    nspp_view v = {NULL, 0, NULL};
    nspp_path path;
    assert_int_equal(nspp_planner_plan(&planner, &v, P(60, 60), P(820, 100), &path), NSPP_OK);
    assert_int_equal(path.n, 2);
    assert_true(nspp_planner_stats_get(&planner)->straight);
}

static void test_planner_stats_and_route_access(void **state)
{
    (void)state;
    nspp_map m = pm_map(&pm_scenarios[1]);
    init_planner(&planner, &m);
    nspp_disk d[3] = {{{300.0f, 350.0f}, 20.0f}, {{500.0f, 520.0f}, 20.0f}, {{650.0f, 330.0f}, 25.0f}};
    nspp_view v = {d, 3, NULL};
    nspp_path path;
    nspp_point s = P(377, 60), g = P(377, 820);
    assert_int_equal(nspp_planner_plan(&planner, &v, s, g, &path), NSPP_OK);
    const nspp_planner_stats *st = nspp_planner_stats_get(&planner);
    assert_int_equal(st->n_sites, st->n_static_sites + 3 * 8 + 1);
    assert_true(st->n_vertices > 0 && st->n_edges > 0 && st->n_kept > 0 && st->n_kept < st->n_edges);
    assert_int_equal(st->n_path, path.n);
    const nspp_graph *g_ = nspp_planner_gvd(&planner);
    int nr = 0;
    const nspp_graph_index *route = nspp_planner_route(&planner, &nr);
    assert_int_equal(nr, st->n_route);
    assert_int_equal(g_->pt[route[0]].x, s.x);
    assert_int_equal(g_->pt[route[nr - 1]].y, g.y);
    for (int i = 1; i + 1 < nr; i++)
        assert_true(nspp_planner_is_nav(&planner, route[i]));
    assert_true(st->path_len_px <= st->route_len_px + 1e-3f);
    printf("  fig12b + 3 disks: %d static sites, %d sites, %d vertices, %d edges, %d kept, route %d -> path %d\n",
           st->n_static_sites, st->n_sites, st->n_vertices, st->n_edges, st->n_kept, nr, path.n);
}

static void test_planner_circle_world(void **state)
{
    (void)state;
    static const nspp_point box[] = {{400, 400}, {480, 400}, {480, 480}, {400, 480}};
    static const nspp_polygon one[] = {{box, 4}};
    nspp_map m = {{0, 0, 880, 880}, NSPP_WORLD_CIRCLE, one, 1};
    init_planner(&planner, &m);
    nspp_view v = {NULL, 0, NULL};
    nspp_path path;
    nspp_point s = P(440, 200), g = P(440, 700);
    assert_int_equal(nspp_planner_plan(&planner, &v, s, g, &path), NSPP_OK);
    assert_path_valid(&m, NULL, 0, s, g, &path);
    assert_int_equal(nspp_planner_plan(&planner, &v, s, P(60, 60), &path), NSPP_ERR_INVALID); /* corner: outside */
}

#if NSPP_MAX_DISKS >= 24
/* Plan from s to g in view v with the given attach radius; *most: the larger attach count. */
static nspp_status plan_attach(float radius_px, const nspp_map *m, const nspp_view *v, nspp_point s, nspp_point g,
                               nspp_path *path, int *most)
{
    nspp_planner_def def = nspp_planner_def_default();
    def.attach_radius_px = radius_px;
    assert_int_equal(nspp_planner_init(&planner2, &def, m), NSPP_OK);
    const nspp_status st = nspp_planner_plan(&planner2, v, s, g, path);
    const nspp_planner_stats *ps = nspp_planner_stats_get(&planner2);
    *most = ps->n_attach_start > ps->n_attach_goal ? ps->n_attach_start : ps->n_attach_goal;
    return st;
}

/* NSPP_MAX_ATTACH at its boundary (config.h): a start in a crowd of disks attaches to every
 * visible navigation point within the attach radius. Growing the radius, the last plan
 * that fits uses exactly NSPP_MAX_ATTACH links and is valid; the next is
 * NSPP_ERR_CAPACITY naming NSPP_MAX_ATTACH and at least one link more, with no path. */
static void test_planner_attach_capacity_boundary(void **state)
{
    (void)state;
    static const nspp_map m = {{0, 0, 880, 880}, NSPP_WORLD_RECT, NULL, 0};
    static nspp_disk d[NSPP_MAX_DISKS];
    int nd = 0;
    uint32_t seed = 7u;
    /* 24 small disks on a jittered lattice around the start, the row of the start
     * unjittered, so a disk closes the straight way to the goal; the start sees many
     * navigation points between them. */
    for (int y = 240; y <= 640; y += 100)
        for (int x = 100; x <= 500; x += 100) {
            if (x == 300 && y == 440)
                continue;
            seed = seed * 1664525u + 1013904223u;
            const float jx = (float)((seed >> 9) % 21u) - 10.0f, jy = (float)((seed >> 17) % 21u) - 10.0f;
            d[nd].c.x = (float)x + (y == 440 ? 0.0f : jx);
            d[nd].c.y = (float)y + (y == 440 ? 0.0f : jy);
            d[nd].r = 6.0f;
            nd++;
        }
    const nspp_view v = {d, nd, NULL};
    const nspp_point s = P(300, 437), g = P(820, 440); /* off the row: no ties in distance */
    nspp_path path;
    int most = 0;
    float lo = 10.0f, hi = 1300.0f;
    assert_int_equal(plan_attach(lo, &m, &v, s, g, &path, &most), NSPP_OK);
    assert_int_equal(plan_attach(hi, &m, &v, s, g, &path, &most), NSPP_ERR_CAPACITY);
    while (hi - lo > 1e-3f) { /* the attach counts grow with the radius */
        const float mid = 0.5f * (lo + hi);
        if (plan_attach(mid, &m, &v, s, g, &path, &most) == NSPP_OK)
            lo = mid;
        else
            hi = mid;
    }
    path.n = 7;
    assert_int_equal(plan_attach(hi, &m, &v, s, g, &path, &most), NSPP_ERR_CAPACITY);
    assert_int_equal(path.n, 0);
#if NSPP_CAPACITY_INFO
    const nspp_capacity_info *ci = nspp_planner_capacity(&planner2);
    assert_int_equal(ci->limit, NSPP_LIMIT_ATTACH);
    assert_string_equal(nspp_limit_name(ci->limit), "NSPP_MAX_ATTACH");
    assert_string_equal(nspp_limit_what(ci->limit), "attach links");
    assert_int_equal(nspp_limit_value(ci->limit), NSPP_MAX_ATTACH);
    assert_int_equal(ci->needed, NSPP_MAX_ATTACH + 1);
    assert_true(ci->at_least);
#endif
    assert_int_equal(plan_attach(lo, &m, &v, s, g, &path, &most), NSPP_OK);
    assert_int_equal(most, NSPP_MAX_ATTACH);
    assert_path_valid(&m, d, nd, s, g, &path);
    printf("  %d disks: %d attach links fit at radius %.3f px, one more at %.3f px\n", nd, most, (double)lo, (double)hi);
}
#endif

/* Seeded free point of map m (clearance >= CLEAR + 1 from obstacles, clear of disks). */
static nspp_point free_point(const nspp_map *m, const nspp_disk *d, int nd, uint32_t *seed)
{
    const int w = m->bounds.x1 - 60, h = m->bounds.y1 - 60;
    for (;;) {
        *seed = *seed * 1664525u + 1013904223u;
        const nspp_point q = {30 + (int)((*seed >> 8) % (uint32_t)w), 30 + (int)((*seed >> 4) % (uint32_t)h)};
        int ok = nspp_gvd_static_clearance(m, nspp_vec_of(q)) >= CLEAR + 1.0f;
        for (int j = 0; j < nd && ok; j++)
            ok = hypot(q.x - d[j].c.x, q.y - d[j].c.y) >= d[j].r + CLEAR + 1;
        if (ok)
            return q;
    }
}

/* docs/scale.md: a window that covers the floor is the paper's full build (same sites in
 * the same order, so the same path point for point), on every paper map with 0 ... 3
 * disks in view; a window smaller than the floor gives valid paths, and a route whenever
 * the full build has one (the full diagram is the fallback). */
static void test_planner_window_covering_the_floor_equals_the_full_build(void **state)
{
    (void)state;
    if (NSPP_MAX_WINDOW_SITES == 0) /* windows compiled out (the firmware's capacities) */
        skip();
    uint32_t seed = 21u;
    int windowed = 0, spliced = 0;
    for (int s = 0; s < PM_N_SCENARIOS; s++) {
        nspp_map m = pm_map(&pm_scenarios[s]);
        nspp_planner_def def = nspp_planner_def_default();
        assert_int_equal(nspp_planner_init(&planner, &def, &m), NSPP_OK);
        def.window_px = 880.0f;
        assert_int_equal(nspp_planner_init(&planner2, &def, &m), NSPP_OK);
        for (int trial = 0; trial < 16; trial++) {
            nspp_disk d[3];
            const int nd = trial % 4;
            for (int j = 0; j < nd; j++)
                d[j] = (nspp_disk){nspp_vec_of(free_point(&m, d, j, &seed)), 20.0f};
            const nspp_point a = free_point(&m, d, nd, &seed), b = free_point(&m, d, nd, &seed);
            const nspp_view v = {d, nd, NULL};
            nspp_path full, win;
            const nspp_status sf = nspp_planner_plan(&planner, &v, a, b, &full);
            planner2.def.window_px = 880.0f; /* covers the floor from anywhere */
            assert_int_equal(nspp_planner_plan(&planner2, &v, a, b, &win), sf);
            assert_false(nspp_planner_stats_get(&planner2)->windowed);
            assert_int_equal(win.n, full.n);
            assert_memory_equal(win.p, full.p, sizeof full.p[0] * (size_t)full.n);
            planner2.def.window_px = 120.0f; /* smaller than the floor */
            const nspp_status sw = nspp_planner_plan(&planner2, &v, a, b, &win);
            windowed += nspp_planner_stats_get(&planner2)->windowed;
            if (sf == NSPP_OK)
                assert_int_equal(sw, NSPP_OK);
#if NSPP_ROADMAP_MAX_NODES > 0
            spliced += nspp_planner_stats_get(&planner2)->spliced;
            if (sw == NSPP_OK && nspp_planner_stats_get(&planner2)->spliced) {
                assert_spliced_valid(&m, d, nd, a, b, &win, planner2.wbox);
                continue;
            }
#endif
            if (sw == NSPP_OK)
                assert_path_valid(&m, d, nd, a, b, &win);
        }
    }
    printf("  window 120 px: %d of %d plans windowed, %d of them spliced into the static roadmap\n", windowed,
           16 * PM_N_SCENARIOS, spliced);
    assert_true(windowed > 0);
#if NSPP_ROADMAP_MAX_NODES > 0
    assert_true(spliced > 0);
#endif
}

#if NSPP_ROADMAP_MAX_NODES > 0
/* Exact static clearance along a segment, sampled every 0.25 px. */
static double seg_static_clearance(const nspp_map *m, nspp_point a, nspp_point b)
{
    const double len = hypot((double)(b.x - a.x), (double)(b.y - a.y));
    const int steps = (int)(len * 4) + 1;
    double worst = 1e9;
    for (int k = 0; k <= steps; k++) {
        const double t = (double)k / steps;
        const nspp_vec q = {(float)(a.x + t * (b.x - a.x)), (float)(a.y + t * (b.y - a.y))};
        const double c = nspp_gvd_static_clearance(m, q);
        worst = c < worst ? c : worst;
    }
    return worst;
}

/* The static roadmap of every paper map: each link keeps the clearance (exact oracle);
 * the cost-to-go to a goal: from every node with a finite cost, next[] reaches the goal
 * in fewer than n steps, each jump keeps the clearance, and the jumps add up to the cost
 * (Dijkstra's invariant), which is never shorter than the straight line. */
static void test_planner_roadmap_links_and_cost_to_go(void **state)
{
    (void)state;
    uint32_t seed = 5u;
    for (int s = 0; s < PM_N_SCENARIOS; s++) {
        nspp_map m = pm_map(&pm_scenarios[s]);
        nspp_planner_def def = nspp_planner_def_default();
        def.window_px = 200.0f;
        assert_int_equal(nspp_planner_init(&planner2, &def, &m), NSPP_OK);
        const nspp_roadmap *rm = &planner2.rm;
        assert_true(rm->n_nodes > 10);
        assert_int_equal(nspp_planner_stats_get(&planner2)->n_roadmap_nodes, rm->n_nodes);
        for (int u = 0; u < rm->n_nodes; u++)
            for (int k = (int)rm->off[u]; k < (int)rm->off[u + 1]; k++)
                if ((int)rm->adj[k] > u)
                    assert_true(seg_static_clearance(&m, rm->pt[u], rm->pt[rm->adj[k]]) >= CLEAR - 1e-3);
        /* The bucket index holds every node once, in its bucket. */
        for (int b = 0; b < NSPP_ROADMAP_BUCKETS * NSPP_ROADMAP_BUCKETS; b++)
            for (int u = (int)rm->bucket[b]; u < (int)rm->bucket[b + 1]; u++)
                assert_int_equal(nspp_roadmap_bucket(rm, rm->pt[u]), b);
        assert_int_equal(rm->bucket[NSPP_ROADMAP_BUCKETS * NSPP_ROADMAP_BUCKETS], rm->n_nodes);
        const nspp_point g = free_point(&m, NULL, 0, &seed);
        nspp_gvd_space sp;
        nspp_gvd_space_init(&sp, &m, nspp_planner_grid(&planner2), NULL, 0, CLEAR, g, g);
        nspp_roadmap_goal *cg = &planner2.rm_goal;
        static nspp_graph_index work[NSPP_ROADMAP_GOAL_WORK(NSPP_ROADMAP_MAX_NODES)];
        assert_int_equal(nspp_roadmap_goal_set(rm, cg, &sp, g, 120.0f, work), NSPP_OK);
        assert_null(cg->heap); /* the workspace is lent for the call only */
        int finite = 0;
        for (int u = 0; u < rm->n_nodes; u++) {
            if (!(cg->cost[u] < INFINITY))
                continue;
            finite++;
            double sum = 0.0;
            int steps = 0;
            nspp_point a = rm->pt[u];
            for (nspp_graph_index v = (nspp_graph_index)u; v != NSPP_GRAPH_NONE; v = cg->next[v]) {
                const nspp_point b = cg->next[v] == NSPP_GRAPH_NONE ? g : rm->pt[cg->next[v]];
                if (u % 7 == 0) /* the oracle is slow: every 7th node's whole route */
                    assert_true(seg_static_clearance(&m, a, b) >= CLEAR - 1e-3);
                sum += hypot((double)(b.x - a.x), (double)(b.y - a.y));
                a = b;
                assert_true(++steps <= rm->n_nodes);
            }
            assert_true(fabs(sum - (double)cg->cost[u]) <= 1e-3 * sum + 1e-2);
            assert_true((double)cg->cost[u] >= hypot((double)(g.x - rm->pt[u].x), (double)(g.y - rm->pt[u].y)) - 1e-2);
        }
        assert_true(finite * 10 >= rm->n_nodes * 9); /* the paper's floors are connected */
    }
}

/* Disks the window does not see change nothing: the same spliced path with and without
 * them (views bounded by relevance). */
static void test_planner_splice_ignores_disks_beyond_the_window(void **state)
{
    (void)state;
    nspp_map m = pm_map(&pm_scenarios[0]);
    nspp_planner_def def = nspp_planner_def_default();
    def.window_px = 150.0f;
    assert_int_equal(nspp_planner_init(&planner2, &def, &m), NSPP_OK);
    uint32_t seed = 11u;
    int compared = 0;
    for (int trial = 0; trial < 60 && compared < 12; trial++) {
        const nspp_point a = free_point(&m, NULL, 0, &seed), b = free_point(&m, NULL, 0, &seed);
        const nspp_view v0 = {NULL, 0, NULL};
        nspp_path p0, p1;
        if (nspp_planner_plan(&planner2, &v0, a, b, &p0) != NSPP_OK || !nspp_planner_stats_get(&planner2)->spliced)
            continue;
        const nspp_rect w = planner2.wbox;
        /* Two disks well outside the window and off the path's first point beyond it. */
        nspp_disk d[2];
        int nd = 0;
        for (int guard = 0; guard < 400 && nd < 2; guard++) {
            const nspp_point q = free_point(&m, d, nd, &seed);
            const float R = 20.0f + CLEAR + 8.0f * 3.0f;
            if ((float)q.x > (float)w.x0 - R && (float)q.x < (float)w.x1 + R && (float)q.y > (float)w.y0 - R &&
                (float)q.y < (float)w.y1 + R)
                continue;
            if (hypot((double)(q.x - b.x), (double)(q.y - b.y)) < 80.0)
                continue;
            d[nd++] = (nspp_disk){nspp_vec_of(q), 20.0f};
        }
        if (nd < 2)
            continue;
        const nspp_view v1 = {d, nd, NULL};
        assert_int_equal(nspp_planner_plan(&planner2, &v1, a, b, &p1), NSPP_OK);
        assert_true(nspp_planner_stats_get(&planner2)->spliced);
        assert_int_equal(p1.n, p0.n);
        assert_memory_equal(p1.p, p0.p, sizeof p0.p[0] * (size_t)p0.n);
        compared++;
    }
    assert_true(compared >= 6);
}
#endif

#if WAREHOUSE_ROOM
/* Short legs on a 2000 px warehouse floor: the windowed diagram holds a fraction of the
 * floor's sites, the paths are valid (exact oracle), and no longer than 10 % over the
 * full build's. */
static void test_planner_window_on_a_warehouse_floor(void **state)
{
    (void)state;
    wh_make_floor(2000, &wh);
    nspp_planner_def def = nspp_planner_def_default();
    assert_int_equal(nspp_planner_init(&planner, &def, &wh.map), NSPP_OK);
    def.window_px = 300.0f;
    assert_int_equal(nspp_planner_init(&planner2, &def, &wh.map), NSPP_OK);
    const int n_static = nspp_planner_stats_get(&planner2)->n_static_sites;
    uint32_t seed = 7u;
    int windowed = 0;
    double worst = 0.0;
    for (int trial = 0; trial < 24; trial++) {
        nspp_disk d[3];
        const int nd = trial % 4;
        const int row = 1 + (int)((seed >> 8) % (uint32_t)(wh.n_aisles - 4));
        const nspp_point a = {200 + 60 * (trial % 20), wh.aisle_y[row]};
        /* (one row down: within the window, so the leg's own window; farther legs are
         * spliced, test_planner_splice_on_a_warehouse_floor) */
        const nspp_point b = {a.x + 260, wh.aisle_y[row + 1]};
        seed = seed * 1664525u + 1013904223u;
        for (int j = 0; j < nd; j++) { /* in the aisles between the two ends */
            d[j] = (nspp_disk){{(float)(a.x + 80 + 50 * j), (float)wh.aisle_y[row + (j % 3)]}, 20.0f};
            if (hypot(b.x - d[j].c.x, b.y - d[j].c.y) < 70 || hypot(a.x - d[j].c.x, a.y - d[j].c.y) < 70)
                d[j].c.x += 120.0f;
        }
        const nspp_view v = {d, nd, NULL};
        nspp_path full, win;
        const nspp_status sf = nspp_planner_plan(&planner, &v, a, b, &full);
        const nspp_status sw = nspp_planner_plan(&planner2, &v, a, b, &win);
        const nspp_planner_stats *ws = nspp_planner_stats_get(&planner2);
        if (ws->windowed) {
            windowed++;
            assert_true(ws->n_sites < n_static / 2);
        }
        if (sf == NSPP_OK)
            assert_int_equal(sw, NSPP_OK);
        if (sw != NSPP_OK)
            continue;
#if NSPP_ROADMAP_MAX_NODES > 0
        if (ws->spliced) { /* two rows down is more than the window: spliced (the next test) */
            assert_spliced_valid(&wh.map, d, nd, a, b, &win, planner2.wbox);
            continue;
        }
#endif
        assert_path_valid(&wh.map, d, nd, a, b, &win);
        if (sf == NSPP_OK) {
            const double r = path_len(&win) / path_len(&full);
            worst = r > worst ? r : worst;
        }
    }
    printf("  warehouse 2000 px, window 300 px: %d of 24 plans windowed, worst length ratio to the full build %.4f\n",
           windowed, worst);
    assert_true(windowed >= 12);
    assert_true(worst <= 1.10);
}

#if NSPP_ROADMAP_MAX_NODES > 0
/* Long legs on the 2000 px floor, window 300 px: spliced into the static roadmap, the
 * diagram a small part of the floor's, valid (static clearance on the whole path, the
 * disks on the local part: exact oracle), and the length against the full build's. */
static void test_planner_splice_on_a_warehouse_floor(void **state)
{
    (void)state;
    wh_make_floor(2000, &wh);
    nspp_planner_def def = nspp_planner_def_default();
    assert_int_equal(nspp_planner_init(&planner, &def, &wh.map), NSPP_OK);
    def.window_px = 300.0f;
    assert_int_equal(nspp_planner_init(&planner2, &def, &wh.map), NSPP_OK);
    const int n_static = nspp_planner_stats_get(&planner2)->n_static_sites;
    uint32_t seed = 9u;
    int spliced = 0;
    double worst = 0.0, sum = 0.0;
    for (int trial = 0; trial < 16; trial++) {
        seed = seed * 1664525u + 1013904223u;
        const int r0 = 1 + (int)((seed >> 8) % (uint32_t)(wh.n_aisles - 2));
        seed = seed * 1664525u + 1013904223u;
        const int r1 = 1 + (int)((seed >> 8) % (uint32_t)(wh.n_aisles - 2));
        const nspp_point a = {60 + 13 * trial, wh.aisle_y[r0]}, b = {1940 - 11 * trial, wh.aisle_y[r1]};
        nspp_disk d[3];
        const int nd = trial % 4;
        for (int j = 0; j < nd; j++) /* in the start's aisle and the next ones, ahead of it */
            d[j] = (nspp_disk){{(float)(a.x + 140 + 70 * j), (float)wh.aisle_y[r0 + (j % 2) < wh.n_aisles ? r0 + (j % 2) : r0]},
                               20.0f};
        const nspp_view v = {d, nd, NULL};
        nspp_path full, sp;
        const nspp_status sf = nspp_planner_plan(&planner, &v, a, b, &full);
        const nspp_status ss = nspp_planner_plan(&planner2, &v, a, b, &sp);
        const nspp_planner_stats *st = nspp_planner_stats_get(&planner2);
        if (sf == NSPP_OK)
            assert_int_equal(ss, NSPP_OK);
        if (ss != NSPP_OK)
            continue;
        if (st->spliced) {
            spliced++;
            assert_true(st->n_sites < n_static / 4);
            assert_true(st->n_exits >= 1);
            assert_spliced_valid(&wh.map, d, nd, a, b, &sp, planner2.wbox);
        } else {
            assert_path_valid(&wh.map, d, nd, a, b, &sp);
        }
        if (sf == NSPP_OK) {
            const double r = path_len(&sp) / path_len(&full);
            worst = r > worst ? r : worst;
            sum += r;
        }
    }
    printf("  warehouse 2000 px, window 300 px, long legs: %d of 16 spliced, length ratio to the full build: "
           "mean %.4f, worst %.4f\n", spliced, sum / 16.0, worst);
    assert_true(spliced >= 12);
    assert_true(worst <= 1.30);
}
#endif
#endif

static void test_planner_init_errors(void **state)
{
    (void)state;
    nspp_map m = pm_map(&pm_scenarios[0]);
    nspp_planner_def def = nspp_planner_def_default();
    def.radius_px = 0.0f;
    assert_int_equal(nspp_planner_init(&planner2, &def, &m), NSPP_ERR_INVALID);
    def = nspp_planner_def_default();
    def.cell_px = 0;
    assert_int_equal(nspp_planner_init(&planner2, &def, &m), NSPP_ERR_INVALID);
    def = nspp_planner_def_default();
    nspp_map big = m;
    big.n_obstacles = NSPP_MAX_OBSTACLES + 1;
    assert_int_equal(nspp_planner_init(&planner2, &def, &big), NSPP_ERR_CAPACITY);
#if NSPP_CAPACITY_INFO /* the limit's name and count (compiled out at the firmware capacities) */
    assert_int_equal(nspp_planner_capacity(&planner2)->limit, NSPP_LIMIT_OBSTACLES);
    assert_int_equal(nspp_planner_capacity(&planner2)->needed, NSPP_MAX_OBSTACLES + 1);
    /* A site every 1/20 px on the obstacle edges: more than NSPP_MAX_SITES. */
    def.edge_spacing_px = 0.05f;
    assert_int_equal(nspp_planner_init(&planner2, &def, &m), NSPP_ERR_CAPACITY);
    const nspp_capacity_info *ci = nspp_planner_capacity(&planner2);
    assert_int_equal(ci->limit, NSPP_LIMIT_SITES);
    assert_true(ci->needed > NSPP_MAX_SITES);
#if !CHECK_ON_TARGET /* 8 MB of sites */
    /* The count is the real need: with room for it the same map initialises. */
    static nspp_point room[1 << 20];
    int need = 0;
    const float gclear = 22.0f + 0.70710678f * 4.0f;
    assert_int_equal(nspp_gvd_sites_static(&m, gclear, 0.05f, 80.0f, room, 1 << 20, &need), NSPP_OK);
    assert_int_equal(ci->needed, need);
#endif
#else
    def.edge_spacing_px = 0.05f;
    assert_int_equal(nspp_planner_init(&planner2, &def, &m), NSPP_ERR_CAPACITY);
#endif
    /* A grid larger than NSPP_GRID_MAX_CELLS: named with the cells it needs. */
    def = nspp_planner_def_default();
    def.cell_px = 1;
    nspp_map huge = m;
    huge.bounds.x1 = huge.bounds.y1 = 20000;
    /* (past NSPP_GRID_SPAN_LIMIT: the narrow grid of the firmware says NSPP_ERR_RANGE) */
    assert_int_equal(nspp_planner_init(&planner2, &def, &huge), NSPP_GRID_WIDE ? NSPP_ERR_CAPACITY : NSPP_ERR_RANGE);
#if NSPP_CAPACITY_INFO
    assert_int_equal(nspp_planner_capacity(&planner2)->limit, NSPP_LIMIT_GRID_CELLS);
    assert_int_equal(nspp_planner_capacity(&planner2)->needed, 20000L * 20000L);
#endif
    def = nspp_planner_def_default();
    static const nspp_point bow[] = {{100, 100}, {200, 200}, {200, 100}, {100, 200}};
    static const nspp_polygon bad[] = {{bow, 4}};
    nspp_map mb = {{0, 0, 880, 880}, NSPP_WORLD_RECT, bad, 1};
    def = nspp_planner_def_default();
    assert_int_equal(nspp_planner_init(&planner2, &def, &mb), NSPP_ERR_INVALID);
    printf("  sizeof(nspp_planner) = %lu bytes (NSPP_MAX_SITES %d, NSPP_GRID_MAX_CELLS %d)\n", (unsigned long)sizeof(nspp_planner),
           NSPP_MAX_SITES, NSPP_GRID_MAX_CELLS);
}

#if NSPP_GVD_NARROW_GAPS
static float plan_len(const nspp_path *q)
{
    float len = 0.0f;
    for (int i = 0; i + 1 < q->n; i++)
        len += hypotf((float)(q->p[i + 1].x - q->p[i].x), (float)(q->p[i + 1].y - q->p[i].y));
    return len;
}

/* docs/paper.md#narrow-gaps on the paper's Fig. 12a: robot 4's view at the start. The gap
 * between the middle and the right obstacle is 26 px wide for a robot centre (exact) but
 * the grid's half-cell slack leaves its Voronoi vertices in blocked cells, so the plain
 * GVD goes round; with narrow_gaps the path goes through it, and every segment keeps the
 * exact clearance (sampled oracle). paper_strict ignores the switch. */
static void test_planner_narrow_gaps_through_fig12a_gap(void **state)
{
    (void)state;
    static const nspp_point o1[] = {{150, 360}, {300, 360}, {300, 500}, {150, 500}};
    static const nspp_point o2[] = {{380, 330}, {500, 330}, {540, 470}, {420, 520}};
    static const nspp_point o3[] = {{610, 380}, {740, 380}, {740, 480}, {610, 480}};
    static const nspp_polygon ob[] = {{o1, 4}, {o2, 4}, {o3, 4}};
    const nspp_map m = {{0, 0, 880, 880}, NSPP_WORLD_RECT, ob, 3};
    const nspp_disk dk[3] = {{{126, 60}, 20}, {{251, 60}, 20}, {{377, 60}, 20}};
    const nspp_view view = {dk, 3, NULL};
    const nspp_point s = {503, 60}, g = {503, 820};
    nspp_path plain, narrow, strict_plain, strict_narrow;
    for (int k = 0; k < 4; k++) {
        nspp_planner_def def = nspp_planner_def_default();
        def.narrow_gaps = (k & 1) != 0;
        def.paper_strict = k >= 2;
        assert_int_equal(nspp_planner_init(&planner, &def, &m), NSPP_OK);
        nspp_path *out = k == 0 ? &plain : k == 1 ? &narrow : k == 2 ? &strict_plain : &strict_narrow;
        assert_int_equal(nspp_planner_plan(&planner, &view, s, g, out), NSPP_OK);
        assert_path_valid(&m, dk, 3, s, g, out);
    }
    /* Straight through the gap: 2 x hypot(62, ~390) ~ 772 px; round any obstacle: > 800. */
    assert_true(plan_len(&plain) > 800.0f);
    assert_true(plan_len(&narrow) < 780.0f);
    int in_gap = 0;
    for (int i = 0; i < narrow.n; i++)
        in_gap += narrow.p[i].x > 540 && narrow.p[i].x < 610 && narrow.p[i].y > 380 && narrow.p[i].y < 520;
    assert_true(in_gap >= 1);
    assert_int_equal(strict_narrow.n, strict_plain.n);
    for (int i = 0; i < strict_plain.n; i++) {
        assert_int_equal(strict_narrow.p[i].x, strict_plain.p[i].x);
        assert_int_equal(strict_narrow.p[i].y, strict_plain.p[i].y);
    }
}
#endif

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_planner_paper_maps_valid_and_near_shortest),
        cmocka_unit_test(test_planner_random_views_valid_and_bounded_ratio),
        cmocka_unit_test(test_planner_narrow_corridor),
        cmocka_unit_test(test_planner_regress_own_site_at_corridor_mouth),
        cmocka_unit_test(test_planner_concave_map_ratio),
        cmocka_unit_test(test_planner_priority_view),
        cmocka_unit_test(test_planner_statuses),
        cmocka_unit_test(test_planner_escape_from_inside_a_disk),
        cmocka_unit_test(test_planner_tight_path_start_in_grid_slack),
        cmocka_unit_test(test_planner_deterministic_and_hysteresis),
        cmocka_unit_test(test_planner_straight_segment_first),
        cmocka_unit_test(test_planner_stats_and_route_access),
        cmocka_unit_test(test_planner_circle_world),
#if NSPP_MAX_DISKS >= 24 /* its 24 disks (not at the firmware capacities, 16) */
        cmocka_unit_test(test_planner_attach_capacity_boundary),
#endif
        cmocka_unit_test(test_planner_init_errors),
        cmocka_unit_test(test_planner_window_covering_the_floor_equals_the_full_build),
#if NSPP_GVD_NARROW_GAPS
        cmocka_unit_test(test_planner_narrow_gaps_through_fig12a_gap),
#endif
#if NSPP_ROADMAP_MAX_NODES > 0
        cmocka_unit_test(test_planner_roadmap_links_and_cost_to_go),
        cmocka_unit_test(test_planner_splice_ignores_disks_beyond_the_window),
#endif
#if WAREHOUSE_ROOM
        cmocka_unit_test(test_planner_window_on_a_warehouse_floor),
#if NSPP_ROADMAP_MAX_NODES > 0
        cmocka_unit_test(test_planner_splice_on_a_warehouse_floor),
#endif
#endif
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
