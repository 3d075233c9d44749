/* Warehouse scaling (docs/scale.md): per-plan CPU time against floor area at a fixed
 * shelf density, and per-tick fleet CPU time against the number of robots.
 *
 * Floors: the layout of tools/gen_warehouse.sh (racks 200 x 60 px, 120 px aisles, a
 * 120 px aisle along every wall), 880 ... 8000 px square. Per floor: the planner's init
 * (static grid and sites, once per radius), then two plans with 8 higher-priority robots
 * in view (seeded, in the aisles): a long leg across the floor (west wall aisle to east
 * wall aisle, other row) and a short leg (three rows down, 320 px east). Median CPU time
 * (CLOCK_PROCESS_CPUTIME_ID) over several runs; the log-log slope of time against area
 * between consecutive floors and over the whole range.
 * With the window, a long leg is spliced into the static roadmap (docs/scale.md): its
 * first plan also computes the cost-to-go to the goal (once per goal), printed apart.
 * Reference: one replan on the paper's fig12b (robot 6's leg, 8 robots in view, the
 * leg and disk placement of bench_planner) in the same build.
 * Fleet: N robots of tools/gen_warehouse.sh's crossing pattern, mean CPU time of
 * nspp_fleet_step over the first ticks (kinematic integration), and the slope against N:
 * the full diagram on the 2 000 px floor (4 ... 32), then with the window on the 8 000 px
 * floor and on circle-N (tools/gen_circle.sh), 8 ... 128, with the view bounded by
 * relevance (docs/scale.md#views-bounded-by-relevance) and with every higher robot.
 *
 *   build/bench/scale/bench_scale
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <nspp/fleet.h>
#include <nspp/gvd.h>
#include <nspp/planner.h>

#include "warehouse.h" /* tools/warehouse.h: the floors of tools/gen_warehouse.sh */
#include "paper_maps.h" /* generated from maps/NAME.json (tools/gen_maps.c): the fig12b reference */

/* The window of the windowed rows (docs/scale.md). */
#define WINDOW_PX 300.0f

static nspp_planner planner;
static nspp_fleet fleet;
static wh_floor floor_buf;
/* The windowed 8000 px plan times, for the fig12b comparison. */
static double g_long_8000, g_short_8000;

static double cpu_us(void)
{
    struct timespec t;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
    return (double)t.tv_sec * 1e6 + (double)t.tv_nsec * 1e-3;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* 8 higher-priority robots in the horizontal aisles, seeded, away from start and goal. */
static int place_disks(const wh_floor *f, int S, nspp_point s, nspp_point g, nspp_disk *d, int k)
{
    uint32_t seed = 2021u;
    int n = 0;
    for (int guard = 0; n < k && guard < 100000; guard++) {
        seed = seed * 1664525u + 1013904223u;
        const float x = (float)(60 + (seed >> 8) % (uint32_t)(S - 120));
        seed = seed * 1664525u + 1013904223u;
        const float y = (float)f->aisle_y[(seed >> 8) % (uint32_t)f->n_aisles];
        int ok = hypotf(x - (float)s.x, y - (float)s.y) > 80.0f && hypotf(x - (float)g.x, y - (float)g.y) > 80.0f &&
                 nspp_gvd_static_clearance(&f->map, (nspp_vec){x, y}) > 24.0f;
        for (int j = 0; j < n && ok; j++)
            ok = hypotf(x - d[j].c.x, y - d[j].c.y) > 60.0f;
        if (ok)
            d[n++] = (nspp_disk){{x, y}, 20.0f};
    }
    return n;
}

static double median_plan_us(const nspp_view *v, nspp_point s, nspp_point g, int runs, nspp_status *st, float *len)
{
    double t[64];
    static nspp_path path;
    for (int r = 0; r < runs; r++) {
        const double t0 = cpu_us();
        *st = nspp_planner_plan(&planner, v, s, g, &path);
        t[r] = cpu_us() - t0;
    }
    *len = nspp_planner_stats_get(&planner)->path_len_px;
    qsort(t, (size_t)runs, sizeof t[0], cmp_double);
    return t[runs / 2];
}

/* The yardstick: one replan on fig12b (the leg and 8-disk placement of
 * bench/bench_planner.c), median of 101, in this build. */
static double fig12b_plan_us(void)
{
    const pm_scenario *sc = NULL;
    for (int i = 0; i < PM_N_SCENARIOS; i++)
        if (strcmp(pm_scenarios[i].name, "fig12b") == 0)
            sc = &pm_scenarios[i];
    if (sc == NULL)
        return 0.0;
    const nspp_map m = pm_map(sc);
    const nspp_point s = {754, 60}, g = {754, 820};
    nspp_disk d[8];
    uint32_t seed = 2021u;
    int n = 0;
    for (int guard = 0; n < 8 && guard < 100000; guard++) {
        seed = seed * 1664525u + 1013904223u;
        const float x = (float)(40 + (seed >> 8) % 800);
        seed = seed * 1664525u + 1013904223u;
        const float y = (float)(40 + (seed >> 8) % 800);
        int ok = nspp_gvd_static_clearance(&m, (nspp_vec){x, y}) >= 24.0f && hypotf(x - (float)s.x, y - (float)s.y) > 70.0f &&
                 hypotf(x - (float)g.x, y - (float)g.y) > 70.0f;
        for (int j = 0; j < n && ok; j++)
            ok = hypotf(x - d[j].c.x, y - d[j].c.y) > 60.0f;
        if (ok)
            d[n++] = (nspp_disk){{x, y}, 20.0f};
    }
    nspp_planner_def def = nspp_planner_def_default();
    if (nspp_planner_init(&planner, &def, &m) != NSPP_OK)
        return 0.0;
    const nspp_view v = {d, n, NULL};
    nspp_status st;
    float len;
    return median_plan_us(&v, s, g, 63, &st, &len);
}

static void bench_floors(float window_px)
{
    static const int sizes[] = {880, 2000, 4000, 8000};
    const int nf = (int)(sizeof sizes / sizeof sizes[0]);
    double area[8], t_long[8], t_short[8], first_us[8];
    int rm_nodes[8];
    printf("per-plan CPU time against floor area, window_px %.0f%s (racks 200 x 60 px, aisles 120 px;\n"
           "8 robots in view; median of runs, CLOCK_PROCESS_CPUTIME_ID; NSPP_MAX_SITES %d):\n", (double)window_px,
           window_px > 0.0f ? "" : " (the paper's full diagram)", NSPP_MAX_SITES);
    printf("  %6s %6s %7s %11s | %12s %9s %9s | %12s %9s %9s\n", "floor", "racks", "sites", "init ms", "long leg us",
           "sites", "path px", "short leg us", "sites", "path px");
    for (int i = 0; i < nf; i++) {
        const int S = sizes[i];
        wh_floor *const f = &floor_buf;
        wh_make_floor(S, f);
        nspp_planner_def def = nspp_planner_def_default();
        def.window_px = window_px;
        const double t0 = cpu_us();
        const nspp_status si = nspp_planner_init(&planner, &def, &f->map);
        const double t_init = cpu_us() - t0;
        if (si != NSPP_OK) {
            const nspp_capacity_info *c = nspp_planner_capacity(&planner);
            printf("  %6d %6d  init: %s (%s: %ld needed, %s %ld)\n", S, f->n_racks, nspp_status_str(si),
                   nspp_limit_what(c->limit), (long)c->needed, nspp_limit_name(c->limit), nspp_limit_value(c->limit));
            area[i] = 0.0;
            continue;
        }
        const int n_static = nspp_planner_stats_get(&planner)->n_static_sites;
        const nspp_point ls = {30, f->aisle_y[1]}, lg = {S - 30, f->aisle_y[f->n_aisles - 2]};
        const int mid = f->n_aisles / 2;
        const nspp_point ss = {S / 2 - 160, f->aisle_y[mid - 2]}, sg = {S / 2 + 160, f->aisle_y[mid + 1]};
        nspp_disk d[8];
        const int runs = S >= 8000 ? 5 : S >= 4000 ? 9 : 31;
        nspp_view v = {d, place_disks(f, S, ls, lg, d, 8), NULL};
        nspp_status st_l, st_s;
        float len_l, len_s;
        const double t1 = cpu_us();
        nspp_path first;
        (void)nspp_planner_plan(&planner, &v, ls, lg, &first); /* spliced: the cost-to-go to lg, once */
        first_us[i] = cpu_us() - t1;
        t_long[i] = median_plan_us(&v, ls, lg, runs, &st_l, &len_l);
        const int sites_l = nspp_planner_stats_get(&planner)->n_sites;
        const int win_l = nspp_planner_stats_get(&planner)->windowed + nspp_planner_stats_get(&planner)->spliced;
        rm_nodes[i] = nspp_planner_stats_get(&planner)->n_roadmap_nodes;
        v.n_disks = place_disks(f, S, ss, sg, d, 8);
        t_short[i] = median_plan_us(&v, ss, sg, runs, &st_s, &len_s);
        const int sites_s = nspp_planner_stats_get(&planner)->n_sites;
        const int win_s = nspp_planner_stats_get(&planner)->windowed + nspp_planner_stats_get(&planner)->spliced;
        area[i] = (double)S * (double)S;
        printf("  %6d %6d %7d %11.1f | %12.0f %8d%c %9.0f | %12.0f %8d%c %9.0f%s%s\n", S, f->n_racks, n_static,
               t_init * 1e-3, t_long[i], sites_l, " ws"[win_l], (double)len_l, t_short[i], sites_s,
               " ws"[win_s], (double)len_s, st_l == NSPP_OK ? "" : "  long: no plan",
               st_s == NSPP_OK ? "" : "  short: no plan");
    }
    if (window_px > 0.0f) {
        printf("  static roadmap (built by init) and the long leg's first plan (its cost-to-go, once per goal):\n");
        for (int i = 0; i < nf; i++)
            if (area[i] > 0.0)
                printf("    %5d px: %6d roadmap nodes, first plan %8.0f us\n", sizes[i], rm_nodes[i], first_us[i]);
    }
    printf("  log-log slope of plan time against area (target <= 0.2):\n");
    int first = -1, last = -1;
    for (int i = 0; i < nf; i++) {
        if (area[i] <= 0.0)
            continue;
        if (first < 0)
            first = i;
        if (last >= 0)
            printf("    %5d -> %5d px: long leg %.2f, short leg %.2f\n", sizes[last], sizes[i],
                   log(t_long[i] / t_long[last]) / log(area[i] / area[last]),
                   log(t_short[i] / t_short[last]) / log(area[i] / area[last]));
        last = i;
    }
    if (window_px > 0.0f && area[nf - 1] > 0.0) {
        g_long_8000 = t_long[nf - 1];
        g_short_8000 = t_short[nf - 1];
    }
    if (first >= 0 && last > first)
        printf("    %5d -> %5d px: long leg %.2f, short leg %.2f\n", sizes[first], sizes[last],
               log(t_long[last] / t_long[first]) / log(area[last] / area[first]),
               log(t_short[last] / t_short[first]) / log(area[last] / area[first]));
}

/* Mean CPU time of nspp_fleet_step over the first `ticks` ticks (kinematic integration);
 * -1 when the fleet does not start. */
static double fleet_tick_ms(const nspp_map *map, const nspp_robot_def *rd, int N, float window_px, bool bounded,
                            int ticks)
{
    nspp_fleet_def def = nspp_fleet_def_default();
    def.map = map;
    def.robots = rd;
    def.n_robots = N;
    def.planner.window_px = window_px;
    def.bounded_view = bounded;
    if (nspp_fleet_init(&fleet, &def) != NSPP_OK)
        return -1.0;
    static nspp_wheels w[NSPP_MAX_ROBOTS];
    /* The first tick computes every agent's cost-to-go to its goal (once per goal,
     * docs/scale.md#the-static-roadmap): not counted. */
    if (window_px > 0.0f) {
        (void)nspp_fleet_step(&fleet, 0.038f, w);
        nspp_fleet_integrate(&fleet, w, 0.038f);
    }
    double sum = 0.0;
    for (int k = 0; k < ticks; k++) {
        const double t0 = cpu_us();
        (void)nspp_fleet_step(&fleet, 0.038f, w);
        sum += cpu_us() - t0;
        nspp_fleet_integrate(&fleet, w, 0.038f);
    }
    return sum / ticks * 1e-3;
}

static void print_slopes(const int *counts, const double *t, int nc)
{
    printf("  log-log slope of tick time against robots (target <= 1.2):");
    for (int i = 1; i < nc; i++)
        if (t[i] > 0.0 && t[i - 1] > 0.0)
            printf(" %d->%d %.2f", counts[i - 1], counts[i], log(t[i] / t[i - 1]) / log((double)counts[i] / counts[i - 1]));
    if (nc > 1 && t[0] > 0.0 && t[nc - 1] > 0.0)
        printf(", %d->%d %.2f", counts[0], counts[nc - 1],
               log(t[nc - 1] / t[0]) / log((double)counts[nc - 1] / counts[0]));
    printf("\n");
}

/* The paper's full diagram on the 2 000 px floor, 4 ... 32 robots (the reference). */
static void bench_fleet_full(void)
{
    static const int counts[] = {4, 8, 16, 32};
    const int nc = (int)(sizeof counts / sizeof counts[0]);
    const int TICKS = 60;
    wh_floor *const f = &floor_buf;
    wh_make_floor(2000, f);
    double t[8];
    printf("per-tick fleet CPU time against robots, window_px 0 (2000 px floor, crossing pattern, kinematic\n"
           "integration, mean over the first %d ticks of nspp_fleet_step; NSPP_MAX_ROBOTS %d):\n", TICKS,
           NSPP_MAX_ROBOTS);
    printf("  %6s %12s %12s\n", "robots", "ms per tick", "ms per robot");
    for (int i = 0; i < nc; i++) {
        static nspp_robot_def rd[NSPP_MAX_ROBOTS];
        const int N = wh_make_robots(f, counts[i], rd);
        t[i] = N > 0 ? fleet_tick_ms(&f->map, rd, N, 0.0f, true, TICKS) : -1.0;
        printf("  %6d %12.2f %12.3f\n", counts[i], t[i], t[i] / counts[i]);
    }
    print_slopes(counts, t, nc);
}

/* circle-N (tools/gen_circle.sh): N robots on a circle whose radius keeps circle32's
 * spacing, each to the antipodal point; returns the world's size. */
static int circle_robots(int N, nspp_robot_def *rd)
{
    int R = (int)((float)N * 860.0f / 32.0f + 0.5f);
    if (R < 260)
        R = 260;
    const int S = 2 * (R + 140);
    const float c = 0.5f * (float)S;
    for (int k = 0; k < N; k++) {
        const float a = 2.0f * NSPP_PI * (float)k / (float)N;
        const float cs = cosf(a), sn = sinf(a);
        rd[k] = (nspp_robot_def){k + 1, 20.0f, {c + (float)R * cs, c + (float)R * sn}, {c - (float)R * cs, c - (float)R * sn},
                                 a + NSPP_PI, 100.0f, 0, 0.0f};
    }
    return S;
}

/* Fleet size 8 ... 128 with the window: the 8 000 px warehouse floor (crossing pattern)
 * and circle-N, each with the view bounded by relevance and with every higher robot. */
static void bench_fleet_window(void)
{
    static const int counts[] = {8, 16, 32, 64, 128};
    const int nc = (int)(sizeof counts / sizeof counts[0]);
    const int TICKS = 60;
    wh_floor *const f = &floor_buf;
    for (int kind = 0; kind < 2; kind++) {
        double t[2][8];
        if (kind == 0) {
            wh_make_floor(8000, f);
            printf("per-tick fleet CPU time against robots, window_px %.0f, 8000 px warehouse floor (%d racks, crossing\n"
                   "pattern), kinematic integration, mean over %d ticks of nspp_fleet_step after the first; NSPP_MAX_ROBOTS %d:\n",
                   (double)WINDOW_PX, f->n_racks, TICKS, NSPP_MAX_ROBOTS);
        } else {
            printf("per-tick fleet CPU time against robots, window_px %.0f, circle-N (tools/gen_circle.sh: radius N x 860/32\n"
                   "px, circular world, empty), kinematic integration, mean over %d ticks after the first:\n",
                   (double)WINDOW_PX, TICKS);
        }
        printf("  %6s %7s | %12s %12s | %12s %12s\n", "robots", "floor", "bounded ms", "ms per robot", "every-robot ms",
               "ms per robot");
        for (int i = 0; i < nc; i++) {
            static nspp_robot_def rd[NSPP_MAX_ROBOTS];
            const int N = counts[i];
            int S = 8000;
            nspp_map cmap;
            const nspp_map *map = &f->map;
            if (N > NSPP_MAX_ROBOTS || (kind == 0 && wh_make_robots(f, N, rd) == 0)) {
                printf("  %6d  (more than NSPP_MAX_ROBOTS or the floor's slots)\n", N);
                t[0][i] = t[1][i] = -1.0;
                continue;
            }
            if (kind == 1) {
                S = circle_robots(N, rd);
                cmap = (nspp_map){{0, 0, S, S}, NSPP_WORLD_CIRCLE, NULL, 0};
                map = &cmap;
            }
            t[0][i] = fleet_tick_ms(map, rd, N, WINDOW_PX, true, TICKS);
            t[1][i] = fleet_tick_ms(map, rd, N, WINDOW_PX, false, TICKS);
            printf("  %6d %7d | %12.2f %12.3f | %12.2f %12.3f\n", N, S, t[0][i], t[0][i] / N, t[1][i], t[1][i] / N);
        }
        printf("  bounded view:");
        print_slopes(counts, t[0], nc);
        printf("  every robot: ");
        print_slopes(counts, t[1], nc);
    }
}

/* The robots of a fleet that are not done: phase aside, position, goal, the robots near
 * the goal (diagnostics of --complete, NSPP_BENCH_DUMP set). */
static void dump_not_done(const nspp_fleet *fl)
{
    for (int i = 0; i < fl->n; i++) {
        const nspp_agent *ag = nspp_fleet_agent(fl, i);
        if (nspp_agent_done(ag))
            continue;
        const nspp_robot *r = nspp_fleet_robot(fl, i);
        const nspp_vec g = r->def.goal;
        printf("      robot %d: state %d aside %d for %d asides %d aside_t %.1f waits_for %d plan %d yield %.1f noprog %.1f "
               "pos (%.1f, %.1f) leg goal (%.0f, %.0f) goal (%.0f, %.0f)\n",
               r->def.priority, (int)ag->state, (int)ag->aside, (int)ag->aside_for, (int)ag->asides, (double)ag->aside_t,
               (int)ag->waits_for, (int)ag->plan_status, (double)ag->yield_left_s, (double)ag->noprog_s, (double)r->pos.x,
               (double)r->pos.y, (double)ag->leg_goal.x, (double)ag->leg_goal.y, (double)g.x, (double)g.y);
        for (int j = 0; j < fl->n; j++) {
            const nspp_robot *b = nspp_fleet_robot(fl, j);
            const float d = sqrtf((b->pos.x - r->pos.x) * (b->pos.x - r->pos.x) + (b->pos.y - r->pos.y) * (b->pos.y - r->pos.y));
            if (j != i && d < 120.0f)
                printf("        near it: robot %d at (%.1f, %.1f) %.1f px, state %d aside %d waits_for %d, its goal (%.0f, %.0f)\n",
                       b->def.priority, (double)b->pos.x, (double)b->pos.y, (double)d, (int)nspp_fleet_agent(fl, j)->state,
                       (int)nspp_fleet_agent(fl, j)->aside, nspp_fleet_agent(fl, j)->waits_for, (double)b->def.goal.x,
                       (double)b->def.goal.y);
        }
        for (int j = 0; j < fl->n; j++) {
            const nspp_robot *b = nspp_fleet_robot(fl, j);
            const float d = sqrtf((b->pos.x - g.x) * (b->pos.x - g.x) + (b->pos.y - g.y) * (b->pos.y - g.y));
            if (j != i && d < 120.0f)
                printf("        near its goal: robot %d at %.1f px, state %d aside %d, its goal (%.0f, %.0f)\n", b->def.priority,
                       (double)d, (int)nspp_fleet_agent(fl, j)->state, (int)nspp_fleet_agent(fl, j)->aside,
                       (double)b->def.goal.x, (double)b->def.goal.y);
        }
    }
}

/* 128 robots to the end on the kinematic integrator (no physics): the 8 000 px warehouse
 * floor's crossing pattern and circle-128, window 300 px, bounded view: ticks, arrivals,
 * the smallest gap between two robots and to a rack at any tick, mean tick time. */
static void bench_fleet_complete(int only)
{
    const int N = 128 <= NSPP_MAX_ROBOTS ? 128 : NSPP_MAX_ROBOTS - NSPP_MAX_ROBOTS % 2, MAX_TICKS = getenv("NSPP_BENCH_TICKS") != NULL ? atoi(getenv("NSPP_BENCH_TICKS")) : 12000;
    wh_floor *const f = &floor_buf;
    printf("%d robots to the end, window_px %.0f, bounded view, kinematic integration (at most %d ticks):\n", N,
           (double)WINDOW_PX, MAX_TICKS);
    for (int kind = 0; kind < 2; kind++) {
        if (only >= 0 && kind != only)
            continue;
        static nspp_robot_def rd[NSPP_MAX_ROBOTS];
        nspp_map cmap;
        const nspp_map *map = &f->map;
        int S = 8000;
        if (kind == 0) {
            wh_make_floor(8000, f);
            if (wh_make_robots(f, N, rd) == 0)
                continue;
        } else {
            S = circle_robots(N, rd);
            cmap = (nspp_map){{0, 0, S, S}, NSPP_WORLD_CIRCLE, NULL, 0};
            map = &cmap;
        }
        nspp_fleet_def def = nspp_fleet_def_default();
        def.map = map;
        def.robots = rd;
        def.n_robots = N;
        def.planner.window_px = WINDOW_PX;
        if (nspp_fleet_init(&fleet, &def) != NSPP_OK) {
            printf("  %s: nspp_fleet_init failed\n", kind == 0 ? "warehouse" : "circle");
            continue;
        }
        static nspp_wheels w[NSPP_MAX_ROBOTS];
        float min_gap = INFINITY, min_rack = INFINITY;
        double sum = 0.0;
        int t = 0;
        double sum_part = 0.0;
        for (; t < MAX_TICKS && !nspp_fleet_done(&fleet); t++) {
            const double t0 = cpu_us();
            (void)nspp_fleet_step(&fleet, 0.038f, w);
            sum += cpu_us() - t0;
            sum_part += cpu_us() - t0;
            /* Every 250 ticks: arrivals, the robots without a route and those whose last plan
             * was made on the full diagram (the fallbacks), the mean tick since the last line. */
            if ((t + 1) % 250 == 0) {
                int arr = 0, no_route = 0, full = 0;
                for (int i = 0; i < N; i++) {
                    const nspp_agent *ag = nspp_fleet_agent(&fleet, i);
                    const nspp_planner_stats *ps = nspp_planner_stats_get(&ag->planner);
                    arr += ag->state == NSPP_ROBOT_ARRIVED;
                    no_route += ag->state == NSPP_ROBOT_WAIT_ROUTE;
                    full += ag->state != NSPP_ROBOT_ARRIVED && ps->n_sites > 0 && !ps->windowed;
                }
                printf("    tick %5d: %3d arrived, %2d without a route, %2d last planned on the full diagram, %.1f ms per tick\n",
                       t + 1, arr, no_route, full, sum_part / 250.0 * 1e-3);
                /* Every robot not done once all have arrived once: its phase aside, where it is,
                 * its goal and the peers near that goal. */
                if (getenv("NSPP_BENCH_DUMP") != NULL && arr >= N - 2 && (t + 1) % 1000 == 0)
                    dump_not_done(&fleet);
                fflush(stdout);
                sum_part = 0.0;
            }
            nspp_fleet_integrate(&fleet, w, 0.038f);
            for (int i = 0; i < N; i++) {
                const nspp_robot *a = nspp_fleet_robot(&fleet, i);
                if (kind == 0) {
                    const float c = nspp_gvd_static_clearance(map, a->pos) - a->def.radius_px;
                    min_rack = c < min_rack ? c : min_rack;
                }
                for (int j = i + 1; j < N; j++) {
                    const nspp_robot *b = nspp_fleet_robot(&fleet, j);
                    const float dx = a->pos.x - b->pos.x, dy = a->pos.y - b->pos.y;
                    if (fabsf(dx) > 60.0f || fabsf(dy) > 60.0f)
                        continue;
                    const float g = sqrtf(dx * dx + dy * dy) - a->def.radius_px - b->def.radius_px;
                    min_gap = g < min_gap ? g : min_gap;
                }
            }
        }
        int arrived = 0;
        for (int i = 0; i < N; i++)
            arrived += nspp_fleet_robot(&fleet, i)->state == NSPP_ROBOT_ARRIVED;
        if (getenv("NSPP_BENCH_DUMP") != NULL) {
            dump_not_done(&fleet);
            /* Ten more ticks of every robot not done: heading, wheels, mode, path. */
            for (int s = 0; s < 10; s++) {
                (void)nspp_fleet_step(&fleet, 0.038f, w);
                for (int i = 0; i < N; i++) {
                    const nspp_agent *ag = nspp_fleet_agent(&fleet, i);
                    const nspp_robot *r = nspp_fleet_robot(&fleet, i);
                    if (nspp_agent_done(ag))
                        continue;
                    printf("      +%d robot %d: pos (%.2f, %.2f) heading %.4f wheels %.2f %.2f mode %d state %d guarding %d path",
                           s, r->def.priority, (double)r->pos.x, (double)r->pos.y, (double)r->heading_rad, (double)w[i].vl,
                           (double)w[i].vr, (int)ag->mode, (int)ag->state, (int)ag->guarding);
                    for (int k = 0; k < ag->path.n; k++)
                        printf(" (%d, %d)", (int)ag->path.p[k].x, (int)ag->path.p[k].y);
                    printf("\n");
                }
                nspp_fleet_integrate(&fleet, w, 0.038f);
            }
        }
        printf("  %-9s %5d px: %5d ticks (%.1f s), %3d of %d arrived, min robot gap %.2f px", kind == 0 ? "warehouse" : "circle",
               S, t, (double)t * 0.038, arrived, N, (double)min_gap);
        if (kind == 0)
            printf(", min rack clearance %.2f px", (double)min_rack);
        printf(", %.2f ms per tick\n", t > 0 ? sum / t * 1e-3 : 0.0);
    }
}

int main(int argc, char **argv)
{
    /* --fleet: the fleet rows only. */
    if (argc > 1 && strcmp(argv[1], "--fleet") == 0) {
        bench_fleet_window();
        return 0;
    }
    /* --complete: the 128-robot runs to the end (minutes: not part of make bench-scale). */
    if (argc > 1 && strcmp(argv[1], "--complete") == 0) {
        bench_fleet_complete(argc > 2 ? atoi(argv[2]) : -1);
        return 0;
    }
    bench_floors(0.0f);
    bench_floors(WINDOW_PX);
    printf("  (w: the diagram covered the window only; s: spliced, the window around the start into the static roadmap)\n");
    const double ref = fig12b_plan_us();
    printf("reference: one replan on fig12b with 8 robots in view (bench_planner's leg), this build: %.0f us;\n"
           "  8000 px long leg with the window: %.2f x, short leg: %.2f x (target <= 2)\n", ref, g_long_8000 / ref,
           g_short_8000 / ref);
    bench_fleet_full();
    bench_fleet_window();
    return 0;
}
