/* One replan per paper-like map: fig12a (three obstacles), fig12b (nine
 * interlaced), fig12c (concave polygon), fig12d (passage-type), fig9 (seven obstacles),
 * each with 1, 3 and 8 higher-priority robots in view. Prints median microseconds per
 * phase (planner phase hook, CLOCK_MONOTONIC, 101 runs), the per-phase counts and the
 * workspace bytes. `--once MAP K` runs a single plan (after init) for callgrind; see
 * bench/planner.mk for the instruction counts.
 *
 *   build/bench/planner/bench_planner            table
 *   build/bench/planner/bench_planner --once fig12b 8
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <nspp/gvd.h>
#include <nspp/planner.h>

#include "paper_maps.h" /* generated from maps/NAME.json (tools/gen_maps.c) */

#define RUNS 101

static nspp_planner planner;

/* The leg each map plans (its straight segment is blocked, so every phase runs). */
static const struct {
    const char *name;
    nspp_point start, goal;
} legs[] = {
    {"fig12a", {503, 60}, {503, 820}}, {"fig12b", {754, 60}, {754, 820}}, {"fig12c", {440, 60}, {440, 820}},
    {"fig12d", {126, 60}, {126, 820}}, {"fig9", {80, 80}, {800, 800}},
};

static double now_us(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e6 + (double)t.tv_nsec * 1e-3;
}

typedef struct phase_clock {
    double at[NSPP_PHASE_COUNT];
} phase_clock;

static void on_phase(void *ctx, nspp_planner_phase ph)
{
    ((phase_clock *)ctx)->at[ph] = now_us();
}

/* Higher-priority robots: seeded positions, free of the static obstacles, the planning
 * robot's start and goal and each other (the same seed for every map). */
static int place_disks(const nspp_map *m, nspp_point s, nspp_point g, int k, nspp_disk *d)
{
    uint32_t seed = 2021u;
    int n = 0, guard = 0;
    while (n < k && guard++ < 100000) {
        seed = seed * 1664525u + 1013904223u;
        float x = (float)(40 + (seed >> 8) % 800);
        seed = seed * 1664525u + 1013904223u;
        float y = (float)(40 + (seed >> 8) % 800);
        nspp_vec c = {x, y};
        if (nspp_gvd_static_clearance(m, c) < 24.0f)
            continue;
        int ok = hypotf(x - (float)s.x, y - (float)s.y) > 70.0f && hypotf(x - (float)g.x, y - (float)g.y) > 70.0f;
        for (int j = 0; j < n && ok; j++)
            ok = hypotf(x - d[j].c.x, y - d[j].c.y) > 60.0f;
        if (!ok)
            continue;
        d[n].c = c;
        d[n].r = 20.0f;
        n++;
    }
    return n;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static double median(double *v, int n)
{
    qsort(v, (size_t)n, sizeof *v, cmp_double);
    return v[n / 2];
}

static const pm_scenario *scenario(const char *name)
{
    for (int i = 0; i < PM_N_SCENARIOS; i++)
        if (strcmp(pm_scenarios[i].name, name) == 0)
            return &pm_scenarios[i];
    return NULL;
}

static int leg_of(const char *name)
{
    for (int i = 0; i < (int)(sizeof legs / sizeof legs[0]); i++)
        if (strcmp(legs[i].name, name) == 0)
            return i;
    return -1;
}

int main(int argc, char **argv)
{
    static phase_clock pc;
    nspp_planner_def def = nspp_planner_def_default();
    def.phase_hook = on_phase;
    def.hook_ctx = &pc;
    const int ks[3] = {1, 3, 8};

    if (argc == 4 && strcmp(argv[1], "--once") == 0) {
        const int l = leg_of(argv[2]);
        const pm_scenario *sc = scenario(argv[2]);
        if (l < 0 || sc == NULL)
            return 2;
        nspp_map m = pm_map(sc);
        def.phase_hook = NULL;
        if (nspp_planner_init(&planner, &def, &m) != NSPP_OK)
            return 1;
        nspp_disk d[8];
        const int nd = place_disks(&m, legs[l].start, legs[l].goal, atoi(argv[3]), d);
        nspp_view v = {d, nd, NULL};
        nspp_path path;
        const nspp_status st = nspp_planner_plan(&planner, &v, legs[l].start, legs[l].goal, &path);
        const nspp_planner_stats *s = nspp_planner_stats_get(&planner);
        printf("%s k=%d: %s, path %d points, %d segment tests\n", argv[2], nd, nspp_status_str(st), path.n, s->n_tests);
        return st == NSPP_OK ? 0 : 1;
    }

    printf("one replan, median of %d runs, microseconds (host: -O2); NSPP_MAX_SITES %d, NSPP_GRID_MAX_CELLS %d\n",
           RUNS, NSPP_MAX_SITES, NSPP_GRID_MAX_CELLS);
    printf("sizeof(nspp_planner) = %zu bytes: grid %zu, voronoi %zu, graph %zu, sites+routes+flags %zu\n",
           sizeof(nspp_planner), sizeof(nspp_grid), sizeof(nspp_voronoi), sizeof(nspp_graph),
           sizeof(nspp_planner) - sizeof(nspp_grid) - sizeof(nspp_voronoi) - sizeof(nspp_graph));
    printf("%-7s %2s %6s %5s %5s %5s %5s %4s | %7s %7s %7s %7s %7s %7s | %8s %6s\n", "map", "k", "sites", "verts",
           "edges", "kept", "tests", "path", "sites", "voronoi", "prune", "attach", "dijkstr", "shortct", "total", "len");
    for (int l = 0; l < (int)(sizeof legs / sizeof legs[0]); l++) {
        const pm_scenario *sc = scenario(legs[l].name);
        nspp_map m = pm_map(sc);
        if (nspp_planner_init(&planner, &def, &m) != NSPP_OK) {
            printf("%s: init failed\n", sc->name);
            return 1;
        }
        for (int ki = 0; ki < 3; ki++) {
            nspp_disk d[8];
            const int nd = place_disks(&m, legs[l].start, legs[l].goal, ks[ki], d);
            nspp_view v = {d, nd, NULL};
            static double ph[NSPP_PHASE_COUNT][RUNS], total[RUNS];
            nspp_path path;
            nspp_status st = NSPP_OK;
            for (int r = 0; r < RUNS; r++) {
                const double t0 = now_us();
                st = nspp_planner_plan(&planner, &v, legs[l].start, legs[l].goal, &path);
                const double t1 = now_us();
                total[r] = t1 - t0;
                for (int p = 0; p + 1 < NSPP_PHASE_COUNT; p++)
                    ph[p][r] = pc.at[p + 1] - pc.at[p];
            }
            const nspp_planner_stats *s = nspp_planner_stats_get(&planner);
            printf("%-7s %2d %6d %5d %5d %5d %5d %4d | %7.1f %7.1f %7.1f %7.1f %7.1f %7.1f | %8.1f %6.1f %s\n", sc->name,
                   nd, s->n_sites, s->n_vertices, s->n_edges, s->n_kept, s->n_tests, path.n, median(ph[0], RUNS),
                   median(ph[1], RUNS), median(ph[2], RUNS), median(ph[3], RUNS), median(ph[4], RUNS),
                   median(ph[5], RUNS), median(total, RUNS), s->path_len_px, st == NSPP_OK ? "" : nspp_status_str(st));
        }
    }
    return 0;
}
