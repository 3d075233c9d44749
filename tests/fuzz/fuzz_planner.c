/* libFuzzer target: bytes -> a map, a planner, a view -> nspp_planner_init and
 * nspp_planner_plan, three times.
 * Input: byte 0: bit 0 world shape (rectangle, circle), bits 1-2 world side (220, 440,
 * 880, 880 px), bits 3-4 cell (4, 8, 16, 4 px), bit 5 paper_strict, bit 6 own_site,
 * bit 7 a third plan with the first path as view.prev; byte 1: radius 5 + (b & 31),
 * margin b >> 5; byte 2: obstacles (b & 15) % 7, disk sites b >> 4; per obstacle one byte
 * (bit 0: axis-aligned rectangle from 4 bytes, else b >> 1 % 6 + 3 vertices, 2 bytes
 * each, any order: bad polygons are fine), then the disk count (byte % 9) and 3 bytes per
 * disk (x, y, radius % 40), then start and target (2 bytes per coordinate, modulo the
 * side + 1). Bytes past the end read as 0.
 * Oracle (abort() on violation): every status is one of nspp_status; the same plan twice
 * gives the same status and path bit for bit; on NSPP_OK the path starts at the start,
 * ends at the target, has 2 ... NSPP_MAX_PATH points, its length is the stats' length,
 * and every segment is free by nspp_gvd_segment_free in the planner's own view, keeps
 * disk radius + radius + margin from every disk's centre (double precision; the first
 * segment may leave a disk the start is inside, moving away from its centre) and
 * radius + margin from the static obstacles and the boundary (exact static clearance,
 * the start's own clearance when the start lies in a blocked grid cell); the plan with
 * view.prev is NSPP_OK too and valid by the same rules. FUZZ_PLANNER_VERBOSE=1 prints each
 * first plan's status, points, length and sites (to read a reproducer). */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <nspp/geom.h>
#include <nspp/gvd.h>
#include <nspp/planner.h>

#define MAX_OBS 6
#define MAX_V 8
#define MAX_DISK 8

static nspp_planner pl;
static nspp_point verts[MAX_OBS][MAX_V];
static nspp_polygon polys[MAX_OBS];
static nspp_map map;
static nspp_disk disks[MAX_DISK];
static int n_disks;
static nspp_point start, goal;
static nspp_planner_def def;

typedef struct reader {
    const uint8_t *d;
    size_t n, at;
} reader;

static unsigned rd8(reader *r)
{
    return r->at < r->n ? r->d[r->at++] : 0u;
}

static int32_t rd_coord(reader *r, int32_t side)
{
    const unsigned v = rd8(r) << 8;
    return (int32_t)((v | rd8(r)) % (unsigned)(side + 1));
}

static void dump(const char *what, int a, int b)
{
    fprintf(stderr, "fuzz oracle: %s (%d, %d)\n", what, a, b);
    fprintf(stderr, "world %d x %d shape %d cell %d radius %.1f margin %.1f strict %d own %d disk_sites %d\n",
            map.bounds.x1, map.bounds.y1, (int)map.shape, def.cell_px, (double)def.radius_px,
            (double)def.margin_px, def.paper_strict, def.own_site, def.disk_sites);
    for (int i = 0; i < map.n_obstacles; i++) {
        fprintf(stderr, "  obstacle %d:", i);
        for (int k = 0; k < polys[i].n; k++)
            fprintf(stderr, " (%d,%d)", polys[i].v[k].x, polys[i].v[k].y);
        fprintf(stderr, "\n");
    }
    for (int k = 0; k < n_disks; k++)
        fprintf(stderr, "  disk (%.1f,%.1f) r %.1f\n", (double)disks[k].c.x, (double)disks[k].c.y, (double)disks[k].r);
    fprintf(stderr, "  start (%d,%d) goal (%d,%d)\n", start.x, start.y, goal.x, goal.y);
}

static void fail(const char *what, int a, int b)
{
    dump(what, a, b);
    abort();
}

static void check_status(nspp_status st)
{
    if (st != NSPP_OK && st != NSPP_ERR_INVALID && st != NSPP_ERR_CAPACITY && st != NSPP_ERR_NO_PATH &&
        st != NSPP_ERR_RANGE)
        fail("status outside nspp_status", (int)st, 0);
}

static double d_point_segment(double px, double py, nspp_point a, nspp_point b)
{
    const double ux = (double)b.x - a.x, uy = (double)b.y - a.y;
    const double l2 = ux * ux + uy * uy;
    double t = l2 > 0.0 ? ((px - a.x) * ux + (py - a.y) * uy) / l2 : 0.0;
    t = t < 0.0 ? 0.0 : t > 1.0 ? 1.0 : t;
    const double dx = a.x + t * ux - px, dy = a.y + t * uy - py;
    return sqrt(dx * dx + dy * dy);
}

/* The documented guarantees of an NSPP_OK path in this view. */
static void check_path(const nspp_path *p, const char *which)
{
    if (p->n < 2 || p->n > NSPP_MAX_PATH)
        fail(which, p->n, 0);
    if (p->p[0].x != start.x || p->p[0].y != start.y || p->p[p->n - 1].x != goal.x || p->p[p->n - 1].y != goal.y)
        fail("path does not run from the start to the target", p->n, 0);
    const float clear = def.radius_px + def.margin_px;
    nspp_gvd_space space;
    nspp_gvd_space_init(&space, &map, nspp_planner_grid(&pl), disks, n_disks, clear, start, goal);
    if (def.paper_strict)
        space.start_inside = 0; /* as the planner: no escape in the literal paper */
    double len = 0.0;
    for (int i = 0; i + 1 < p->n; i++) {
        const nspp_point a = p->p[i], b = p->p[i + 1];
        len += sqrt(((double)b.x - a.x) * ((double)b.x - a.x) + ((double)b.y - a.y) * ((double)b.y - a.y));
        if (!nspp_gvd_segment_free(&space, a, b))
            fail("path segment not free in the planner's own view", i, p->n);
        for (int k = 0; k < n_disks; k++) {
            const double R = (double)disks[k].r + (double)clear;
            const double cx = disks[k].c.x, cy = disks[k].c.y;
            if (d_point_segment(cx, cy, a, b) >= R - 1e-3 * (1.0 + R))
                continue;
            /* The escape: the first segment, from inside the disk, moving away. */
            const double sx = (double)start.x - cx, sy = (double)start.y - cy;
            const bool inside = sx * sx + sy * sy < R * R;
            const double dot = ((double)b.x - a.x) * ((double)a.x - cx) + ((double)b.y - a.y) * ((double)a.y - cy);
            if (!(i == 0 && inside && !def.paper_strict && dot >= -1e-3))
                fail("path segment within a disk's clearance", i, k);
        }
        /* Static obstacles and the boundary, exactly (the grid is the planner's test). */
        float need = clear;
        if (space.start_slack && (i == 0 || (b.x == start.x && b.y == start.y)))
            need = space.start_clear_px < clear ? space.start_clear_px : clear;
        const float got = nspp_gvd_segment_static_clearance(&map, nspp_vec_of(a), nspp_vec_of(b));
        if (got < need - 1e-2f)
            fail("path segment within the static clearance (1/100 px)", i, (int)(1000.0f * (need - got)));
    }
    const double stat = (double)nspp_planner_stats_get(&pl)->path_len_px;
    if (fabs(stat - len) > 1e-3 * (1.0 + len))
        fail("stats path length differs from the path", (int)stat, (int)len);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    reader r = {data, size, 0};
    static const int32_t sides[4] = {220, 440, 880, 880};
    static const int32_t cells[4] = {4, 8, 16, 4};
    const unsigned b0 = rd8(&r), b1 = rd8(&r), b2 = rd8(&r);
    const int32_t side = sides[(b0 >> 1) & 3u];
    map.bounds = (nspp_rect){0, 0, side, side};
    map.shape = (b0 & 1u) ? NSPP_WORLD_CIRCLE : NSPP_WORLD_RECT;
    def = nspp_planner_def_default();
    def.cell_px = cells[(b0 >> 3) & 3u];
    def.paper_strict = (b0 & 0x20u) != 0;
    def.own_site = (b0 & 0x40u) != 0;
    def.radius_px = 5.0f + (float)(b1 & 31u);
    def.margin_px = (float)(b1 >> 5);
    def.disk_sites = (int)(b2 >> 4);
    map.n_obstacles = (int)((b2 & 15u) % 7u);
    for (int i = 0; i < map.n_obstacles; i++) {
        const unsigned kind = rd8(&r);
        nspp_point *v = verts[i];
        if ((kind & 1u) == 0) {
            const int32_t x = rd_coord(&r, side), y = rd_coord(&r, side);
            const int32_t w = 1 + (int32_t)(rd8(&r) % 160u), h = 1 + (int32_t)(rd8(&r) % 160u);
            v[0] = (nspp_point){x, y};
            v[1] = (nspp_point){x + w, y};
            v[2] = (nspp_point){x + w, y + h};
            v[3] = (nspp_point){x, y + h};
            polys[i] = (nspp_polygon){v, 4};
        } else {
            const int n = 3 + (int)((kind >> 1) % 6u);
            for (int k = 0; k < n; k++) {
                const int32_t x = rd_coord(&r, side);
                v[k] = (nspp_point){x, rd_coord(&r, side)};
            }
            polys[i] = (nspp_polygon){v, n};
        }
    }
    map.obstacles = polys;
    n_disks = (int)(rd8(&r) % (MAX_DISK + 1u));
    for (int k = 0; k < n_disks; k++) {
        const float x = (float)rd8(&r) * (float)side / 255.0f, y = (float)rd8(&r) * (float)side / 255.0f;
        disks[k] = (nspp_disk){{x, y}, (float)(rd8(&r) % 40u)};
    }
    start = (nspp_point){rd_coord(&r, side), rd_coord(&r, side)};
    goal = (nspp_point){rd_coord(&r, side), rd_coord(&r, side)};

    const nspp_status sti = nspp_planner_init(&pl, &def, &map);
    check_status(sti);
    if (sti != NSPP_OK)
        return 0;
    nspp_view view = {disks, n_disks, NULL};
    static nspp_path p1, p2, p3;
    const nspp_status st1 = nspp_planner_plan(&pl, &view, start, goal, &p1);
    check_status(st1);
    if (st1 != NSPP_OK && p1.n != 0)
        fail("failed plan with points", (int)st1, p1.n);
    if (st1 == NSPP_OK)
        check_path(&p1, "first path point count");
    /* Nothing of one plan leaks into the next. */
    const nspp_status st2 = nspp_planner_plan(&pl, &view, start, goal, &p2);
    if (st2 != st1 || p2.n != p1.n || memcmp(p1.p, p2.p, sizeof p1.p[0] * (size_t)p1.n) != 0)
        fail("the same plan twice differs", (int)st1, (int)st2);
    if (getenv("FUZZ_PLANNER_VERBOSE") != NULL)
        fprintf(stderr, "plan: %s, %d points, %.1f px, %d sites\n", nspp_status_str(st1), p1.n,
                (double)nspp_planner_stats_get(&pl)->path_len_px, nspp_planner_stats_get(&pl)->n_sites);
    if (st1 == NSPP_OK && (b0 & 0x80u) != 0) {
        view.prev = &p1;
        const nspp_status st3 = nspp_planner_plan(&pl, &view, start, goal, &p3);
        if (st3 != NSPP_OK)
            fail("the plan with the previous path fails", (int)st3, 0);
        check_path(&p3, "hysteresis path point count");
    }
    return 0;
}
