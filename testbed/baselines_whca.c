/* WHCA: windowed space-time prioritized planning (cooperative A* with a reservation
 * table, windowed as in Silver, "Cooperative pathfinding", AIIDE 2005), for the same
 * differential-drive robots as every other method. docs/baselines.md#whca.
 *
 * Every TB_WHCA_REPLAN plan units (and when a leg ends or a robot strays) every robot
 * plans again, in priority order, TB_WHCA_WINDOW units ahead on an 8-connected grid in
 * (x, y, t): straight moves take 2 units, diagonal ones 3, a wait 1 (a unit is the time
 * of half a cell at TB_WHCA_SPEED_FRACTION of the robot's speed). A move is allowed
 * when its segment is free on the library planner's static grid at radius + margin,
 * and when, in every unit it spans, its swept disk (radius + TB_WHCA_PAD_PX) stays
 * apart from every reserved disk: the higher robots' new plans, the parked robots and,
 * for TB_WHCA_HOLD units, the lower robots where they are. Beyond the window the cost
 * is the static grid distance to the goal (a backward Dijkstra per leg): the true-distance
 * heuristic. Ties go to the later time, then to the earlier node: deterministic.
 * The robot tracks its plan in time with the baselines' drive law (look-ahead point). */
#include "baselines_int.h"

#include <limits.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define TB_WHCA_CELL_RADII 0.5f      /* grid cell = this many radii (smallest robot) */
#define TB_WHCA_MIN_CELL_PX 4.0f
#define TB_WHCA_SPEED_FRACTION 0.85f /* planned speed on straight moves; the rest absorbs turns */
#define TB_WHCA_PAD_PX 10.0f         /* planned disk = radius + pad (tracking error) */
#define TB_WHCA_HOLD 4               /* units a lower robot's present disk is reserved */
#define TB_WHCA_MAX_CELLS (1 << 18)
#define TB_WHCA_MAX_NODES (1 << 18)  /* search nodes per plan (bounded memory) */
#define TB_WHCA_GAIN_S 0.25f         /* tracking: position error closed in this time */
#define TB_WHCA_DEADBAND_PX 0.5f
#define TB_WHCA_STRAY_PX 12.0f       /* a robot this far off its plan makes everyone replan */
#define TB_WHCA_MIN_REPLAN_S 0.2f
/* Start already too close to a reserved disk (it lagged): the separation it must keep
 * grows from what it has by this much per unit. */
#define TB_WHCA_GROW_PX_UNIT 2.5f
#define TB_WHCA_INF (INT32_MAX / 4)
/* From the start a robot may move to any cell centre this many cells away. */
#define TB_WHCA_START_REACH 2
#define W TB_WHCA_WINDOW

typedef struct whca_node {
    int32_t cell;
    int32_t parent;
    int32_t g;
    int16_t t;
    uint8_t root; /* the start (the robot's own position) or a wait there */
} whca_node;

typedef struct whca_slot {
    float r;     /* disk radius incl. pad */
    int until;   /* reserved over units [0, until] */
    const nspp_vec *pos; /* W + 1 positions, or one (static) */
    bool fixed;
} whca_slot;

struct tb_whca {
    int gw, gh, cells;
    float c, x0, y0, unit_s;
    uint8_t *mask[NSPP_MAX_ROBOTS];  /* per radius: bit d = move d free from the cell centre */
    int32_t *h[NSPP_MAX_ROBOTS];     /* per robot: grid distance to its goal, units */
    nspp_vec h_goal[NSPP_MAX_ROBOTS];
    bool h_valid[NSPP_MAX_ROBOTS];
    whca_node *nodes;
    int64_t *heap;
    int heap_cap;
    uint32_t *closed;
    size_t closed_words;
    bool has_plan[NSPP_MAX_ROBOTS];
    nspp_vec plan[NSPP_MAX_ROBOTS][W + 1];
    nspp_vec here[NSPP_MAX_ROBOTS];
    bool planned_once;
    float plan_t0;
    nspp_vec leg_goal[NSPP_MAX_ROBOTS];
    bool parked[NSPP_MAX_ROBOTS];
    float radius[NSPP_MAX_ROBOTS];
    whca_slot slots[NSPP_MAX_ROBOTS + NSPP_MAX_MOVERS];
    nspp_vec mover_plan[NSPP_MAX_MOVERS][W + 1]; /* the movers' scripted centres per unit */
    tb_whca_stats stats;
};

static const int k_dx[8] = {1, 0, -1, 0, 1, -1, -1, 1};
static const int k_dy[8] = {0, 1, 0, -1, 1, 1, -1, -1};

void tb_whca_free(tb_whca *w)
{
    if (!w)
        return;
    for (int k = 0; k < NSPP_MAX_ROBOTS; k++) {
        free(w->mask[k]);
        free(w->h[k]);
    }
    free(w->nodes);
    free(w->heap);
    free(w->closed);
    free(w);
}

static nspp_vec centre(const tb_whca *w, int cell)
{
    return bl_v(w->x0 + ((float)(cell % w->gw) + 0.5f) * w->c, w->y0 + ((float)(cell / w->gw) + 0.5f) * w->c);
}

static int cell_of(const tb_whca *w, nspp_vec p)
{
    int cx = (int)floorf((p.x - w->x0) / w->c), cy = (int)floorf((p.y - w->y0) / w->c);
    cx = cx < 0 ? 0 : (cx >= w->gw ? w->gw - 1 : cx);
    cy = cy < 0 ? 0 : (cy >= w->gh ? w->gh - 1 : cy);
    return cy * w->gw + cx;
}

static int neighbour(const tb_whca *w, int cell, int d)
{
    const int x = cell % w->gw + k_dx[d], y = cell / w->gw + k_dy[d];
    if (x < 0 || y < 0 || x >= w->gw || y >= w->gh)
        return -1;
    return y * w->gw + x;
}

int tb_whca_init(tb_baseline_ext *x, int n, char *err, size_t err_len)
{
    tb_whca *w = calloc(1, sizeof *w);
    if (!w) {
        snprintf(err, err_len, "out of memory (whca)");
        return -1;
    }
    x->whca = w;
    float rmin = 1e30f;
    for (int k = 0; k < x->n_radii; k++)
        rmin = fminf(rmin, x->radius[k]);
    w->c = fmaxf(TB_WHCA_MIN_CELL_PX, floorf(TB_WHCA_CELL_RADII * rmin));
    w->x0 = (float)x->map.bounds.x0;
    w->y0 = (float)x->map.bounds.y0;
    w->gw = (int)ceilf((float)(x->map.bounds.x1 - x->map.bounds.x0) / w->c);
    w->gh = (int)ceilf((float)(x->map.bounds.y1 - x->map.bounds.y0) / w->c);
    if (w->gw < 1 || w->gh < 1 || (long)w->gw * w->gh > TB_WHCA_MAX_CELLS) {
        snprintf(err, err_len, "whca: grid of %d x %d cells of %.0f px over its capacity of %d cells", w->gw, w->gh,
                 (double)w->c, TB_WHCA_MAX_CELLS);
        return -1;
    }
    w->cells = w->gw * w->gh;
    /* Static moves per radius: the segment between the two cell centres is free on the
     * planner's grid (radius + margin). */
    for (int k = 0; k < x->n_radii; k++) {
        w->mask[k] = calloc((size_t)w->cells, 1);
        if (!w->mask[k]) {
            snprintf(err, err_len, "out of memory (whca)");
            return -1;
        }
        const nspp_grid *g = nspp_planner_grid(x->planner[k]);
        for (int cell = 0; cell < w->cells; cell++) {
            const nspp_point a = bl_pt(centre(w, cell));
            if (!nspp_grid_point_free(g, a))
                continue;
            for (int d = 0; d < 8; d++) {
                const int nb = neighbour(w, cell, d);
                if (nb >= 0 && nspp_grid_segment_free(g, a, bl_pt(centre(w, nb))))
                    w->mask[k][cell] |= (uint8_t)(1u << d);
            }
        }
    }
    for (int i = 0; i < n; i++) {
        w->h[i] = malloc(sizeof(int32_t) * (size_t)w->cells);
        if (!w->h[i]) {
            snprintf(err, err_len, "out of memory (whca)");
            return -1;
        }
    }
    w->heap_cap = 8 * w->cells + 16 > TB_WHCA_MAX_NODES * 9 + 16 ? 8 * w->cells + 16 : TB_WHCA_MAX_NODES * 9 + 16;
    w->nodes = malloc(sizeof *w->nodes * TB_WHCA_MAX_NODES);
    w->heap = malloc(sizeof *w->heap * (size_t)w->heap_cap);
    w->closed_words = ((size_t)w->cells * (W + 1) + 31) / 32;
    w->closed = malloc(sizeof *w->closed * w->closed_words);
    if (!w->nodes || !w->heap || !w->closed) {
        snprintf(err, err_len, "out of memory (whca)");
        return -1;
    }
    return 0;
}

/* ---------------------------------------------------------------- binary min-heap */
static void heap_push(int64_t *h, int *n, int64_t key)
{
    int i = (*n)++;
    while (i > 0) {
        const int p = (i - 1) / 2;
        if (h[p] <= key)
            break;
        h[i] = h[p];
        i = p;
    }
    h[i] = key;
}

static int64_t heap_pop(int64_t *h, int *n)
{
    const int64_t top = h[0];
    const int64_t last = h[--(*n)];
    int i = 0;
    for (;;) {
        int c = 2 * i + 1;
        if (c >= *n)
            break;
        if (c + 1 < *n && h[c + 1] < h[c])
            c++;
        if (h[c] >= last)
            break;
        h[i] = h[c];
        i = c;
    }
    if (*n > 0)
        h[i] = last;
    return top;
}

/* ---------------------------------------------------------------- moves */
static int move_units(const tb_whca *w, nspp_vec a, nspp_vec b)
{
    const int k = (int)ceilf(bl_len(bl_sub(b, a)) / (0.5f * w->c) - 1e-3f);
    return k < 1 ? 1 : k;
}

/* Backward Dijkstra from robot i's goal over the static moves (straight 2, diagonal 3). */
static void heuristic(tb_baseline_ext *x, int i, nspp_vec goal)
{
    tb_whca *w = x->whca;
    int32_t *h = w->h[i];
    const uint8_t *mask = w->mask[x->planner_of[i]];
    for (int c = 0; c < w->cells; c++)
        h[c] = TB_WHCA_INF;
    const int gc = cell_of(w, goal);
    int n = 0;
    h[gc] = 0;
    heap_push(w->heap, &n, (int64_t)gc);
    while (n > 0) {
        const int64_t key = heap_pop(w->heap, &n);
        const int u = (int)(key & 0xffffffff);
        const int32_t du = (int32_t)(key >> 32);
        if (du > h[u])
            continue;
        for (int d = 0; d < 8; d++) {
            const int v = neighbour(w, u, d);
            if (v < 0)
                continue;
            bool ok;
            if (u == gc)
                ok = tb_route_segment_free(x, i, goal, centre(w, v));
            else
                ok = (mask[u] >> d) & 1u;
            if (!ok)
                continue;
            const int32_t dv = du + (d < 4 ? 2 : 3);
            if (dv < h[v] && n < w->heap_cap) {
                h[v] = dv;
                heap_push(w->heap, &n, ((int64_t)dv << 32) | (int64_t)v);
            }
        }
    }
    w->h_goal[i] = goal;
    w->h_valid[i] = true;
}

/* ---------------------------------------------------------------- reservations */
/* Reserved centre of slot s at unit t. */
static nspp_vec slot_pos(const whca_slot *s, int t)
{
    return s->fixed ? s->pos[0] : s->pos[t > W ? W : t];
}

/* Smallest centre distance between a mover going p0 -> p1 and slot s during unit
 * [t, t + 1] (both linear within it). */
static float unit_gap(const whca_slot *s, int t, nspp_vec p0, nspp_vec p1)
{
    const nspp_vec d0 = bl_sub(p0, slot_pos(s, t)), d1 = bl_sub(p1, slot_pos(s, t + 1));
    const nspp_vec dv = bl_sub(d1, d0);
    const float vv = bl_dot(dv, dv);
    float u = vv > 1e-9f ? -bl_dot(d0, dv) / vv : 0.0f;
    u = u < 0.0f ? 0.0f : (u > 1.0f ? 1.0f : u);
    return bl_len(bl_add(d0, bl_scale(dv, u)));
}

typedef struct search_ctx {
    const whca_slot *slots;
    int n_slots;
    float r;              /* own disk, radius + pad */
    float d0[NSPP_MAX_ROBOTS + NSPP_MAX_MOVERS]; /* the start's distance to each slot */
} search_ctx;

/* Is the move a (unit t) -> b (unit t + k) clear of every reservation? */
static bool move_clear(const search_ctx *sc, nspp_vec a, nspp_vec b, int t, int k)
{
    for (int u = t; u < t + k && u < W; u++) {
        const nspp_vec p0 = bl_add(a, bl_scale(bl_sub(b, a), (float)(u - t) / (float)k));
        const nspp_vec p1 = bl_add(a, bl_scale(bl_sub(b, a), (float)(u + 1 - t) / (float)k));
        for (int j = 0; j < sc->n_slots; j++) {
            const whca_slot *s = &sc->slots[j];
            if (u >= s->until)
                continue;
            float need = sc->r + s->r;
            const float grace = sc->d0[j] - 0.5f + TB_WHCA_GROW_PX_UNIT * (float)u;
            if (grace < need)
                need = grace;
            if (unit_gap(s, u, p0, p1) < need)
                return false;
        }
    }
    return true;
}

/* A move from the start: free on the grid, or, when the robot stands in the margin
 * already (it cut a corner), one that ends in a free cell and does not go deeper. */
static bool root_move_free(const tb_baseline_ext *x, int i, nspp_vec p, nspp_vec q)
{
    if (tb_route_segment_free(x, i, p, q))
        return true;
    const nspp_grid *g = tb_route_grid(x, i);
    if (nspp_grid_point_free(g, bl_pt(p)) || !nspp_grid_point_free(g, bl_pt(q)))
        return false;
    return tb_edges_clearance(x, p, q) >= tb_edges_clearance(x, p, p) - 0.5f;
}

/* Space-time A* for robot i from pos; writes plan[0..W]. Returns false when nothing
 * was found (the plan then holds the robot where it is). */
static bool plan_robot(tb_baseline_ext *x, int i, nspp_vec pos, nspp_vec goal, const search_ctx *sc,
                       nspp_vec *plan)
{
    tb_whca *w = x->whca;
    const int32_t *h = w->h[i];
    const uint8_t *mask = w->mask[x->planner_of[i]];
    const int gc = cell_of(w, goal);
    memset(w->closed, 0, sizeof *w->closed * w->closed_words);
    int nn = 0, nh = 0;
    whca_node *nodes = w->nodes;
    nodes[nn++] = (whca_node){cell_of(w, pos), -1, 0, 0, 1};
    heap_push(w->heap, &nh, 0);
    int found = -1;
    while (nh > 0) {
        const int64_t key = heap_pop(w->heap, &nh);
        const int id = (int)(key & 0xffffffff);
        const whca_node nd = nodes[id];
        if (nd.t >= W) {
            found = id;
            break;
        }
        const size_t bit = (size_t)nd.cell * (W + 1) + (size_t)nd.t;
        if (!nd.root) {
            if (w->closed[bit / 32] & (1u << (bit % 32)))
                continue;
            w->closed[bit / 32] |= 1u << (bit % 32);
        }
        const nspp_vec p = nd.root ? pos : (nd.cell == gc ? goal : centre(w, nd.cell));
        /* Successors: wait and the 8 moves; from the start (its own position, maybe in a
         * margin it cut into), every cell centre within TB_WHCA_START_REACH cells. */
        const int n_succ = nd.root ? 1 + (2 * TB_WHCA_START_REACH + 1) * (2 * TB_WHCA_START_REACH + 1) : 9;
        for (int d = -1; d < n_succ - 1; d++) {
            int cell;
            nspp_vec q;
            if (d < 0) {
                cell = nd.cell;
                q = p;
            } else if (nd.root) {
                const int side = 2 * TB_WHCA_START_REACH + 1;
                const int cx = nd.cell % w->gw + d % side - TB_WHCA_START_REACH;
                const int cy = nd.cell / w->gw + d / side - TB_WHCA_START_REACH;
                if (cx < 0 || cy < 0 || cx >= w->gw || cy >= w->gh)
                    continue;
                cell = cy * w->gw + cx;
                q = cell == gc ? goal : centre(w, cell);
                if (bl_len(bl_sub(q, p)) < 0.5f || !root_move_free(x, i, p, q))
                    continue;
            } else {
                cell = neighbour(w, nd.cell, d);
                if (cell < 0)
                    continue;
                q = cell == gc ? goal : centre(w, cell);
                if ((nd.cell == gc || cell == gc) ? !tb_route_segment_free(x, i, p, q)
                                                  : !((mask[nd.cell] >> d) & 1u))
                    continue;
            }
            if (h[cell] >= TB_WHCA_INF)
                continue;
            const int k = d < 0 ? 1 : move_units(w, p, q);
            const bool at_goal = d < 0 && bl_len(bl_sub(p, goal)) < 0.5f;
            const int t2 = nd.t + k;
            const int tc = t2 > W ? W : t2;
            const bool root = d < 0 && nd.root;
            if (!root) {
                const size_t b2 = (size_t)cell * (W + 1) + (size_t)tc;
                if (tc < W && (w->closed[b2 / 32] & (1u << (b2 % 32))))
                    continue;
            }
            if (!move_clear(sc, p, q, nd.t, k))
                continue;
            if (nn >= TB_WHCA_MAX_NODES || nh >= w->heap_cap) {
                w->stats.capacity++;
                nh = 0;
                break;
            }
            const int32_t g = nd.g + (at_goal ? 0 : k);
            nodes[nn] = (whca_node){cell, id, g, (int16_t)tc, (uint8_t)root};
            const int64_t f = (int64_t)g + h[cell];
            heap_push(w->heap, &nh, (f << 40) | ((int64_t)(W - tc) << 32) | (int64_t)nn);
            nn++;
        }
    }
    if (found < 0) {
        for (int t = 0; t <= W; t++)
            plan[t] = pos;
        return false;
    }
    /* Unroll the chain: each node's position at its unit, linear in between. */
    int chain[W + 2];
    int m = 0;
    for (int id = found; id >= 0 && m < W + 2; id = nodes[id].parent)
        chain[m++] = id;
    nspp_vec prev_p = pos;
    int prev_t = 0;
    plan[0] = pos;
    for (int k = m - 2; k >= 0; k--) {
        const whca_node *nd = &nodes[chain[k]];
        const nspp_vec q = nd->root ? pos : (nd->cell == gc ? goal : centre(w, nd->cell));
        /* The unclamped end of this move (its last node may run past the window). */
        const int t_end = nd->t >= W ? prev_t + move_units(w, prev_p, q) : nd->t;
        const int span = t_end - prev_t > 0 ? t_end - prev_t : 1;
        for (int t = prev_t + 1; t <= t_end && t <= W; t++)
            plan[t] = bl_add(prev_p, bl_scale(bl_sub(q, prev_p), (float)(t - prev_t) / (float)span));
        prev_p = q;
        prev_t = t_end;
    }
    for (int t = prev_t + 1; t <= W; t++)
        plan[t] = prev_p;
    return true;
}

/* Every robot plans again, in priority order. */
static void replan(tb_baseline_ext *x, const tb_agent *ag, int n)
{
    tb_whca *w = x->whca;
    int order[NSPP_MAX_ROBOTS];
    for (int i = 0; i < n; i++)
        order[i] = i;
    for (int i = 1; i < n; i++)
        for (int j = i; j > 0 && ag[order[j]].priority < ag[order[j - 1]].priority; j--) {
            const int t = order[j];
            order[j] = order[j - 1];
            order[j - 1] = t;
        }
    bool done[NSPP_MAX_ROBOTS] = {false};
    for (int i = 0; i < n; i++)
        w->here[i] = ag[i].pos;
    /* The movers' scripts over the window. */
    for (int k = 0; k < x->n_movers; k++) {
        tb_mover m = x->movers[k];
        w->mover_plan[k][0] = m.pos;
        for (int t = 1; t <= W; t++) {
            tb_mover_advance(&m, w->unit_s);
            w->mover_plan[k][t] = m.pos;
        }
    }
    w->stats.rounds++;
    for (int oi = 0; oi < n; oi++) {
        const int i = order[oi];
        done[i] = true;
        w->has_plan[i] = false;
        if (ag[i].arrived)
            continue;
        search_ctx sc;
        sc.r = ag[i].radius_px + TB_WHCA_PAD_PX;
        sc.slots = w->slots;
        sc.n_slots = 0;
        for (int j = 0; j < n; j++) {
            if (j == i)
                continue;
            whca_slot *s = &w->slots[sc.n_slots];
            s->r = ag[j].radius_px + TB_WHCA_PAD_PX;
            if (ag[j].arrived) { /* parked: reserved for good */
                s->fixed = true;
                s->pos = &w->here[j];
                s->until = INT_MAX;
            } else if (done[j]) { /* higher: its new plan */
                s->fixed = false;
                s->pos = w->plan[j];
                s->until = INT_MAX;
            } else { /* lower: where it is, until it could have moved away */
                s->fixed = true;
                s->pos = &w->here[j];
                s->until = TB_WHCA_HOLD;
            }
            sc.d0[sc.n_slots] = bl_len(bl_sub(ag[i].pos, slot_pos(s, 0)));
            sc.n_slots++;
        }
        for (int k = 0; k < x->n_movers; k++) { /* movers: their scripts, reserved */
            whca_slot *s = &w->slots[sc.n_slots];
            s->r = x->movers[k].def.radius_px + TB_WHCA_PAD_PX;
            s->fixed = false;
            s->pos = w->mover_plan[k];
            s->until = INT_MAX;
            sc.d0[sc.n_slots] = bl_len(bl_sub(ag[i].pos, slot_pos(s, 0)));
            sc.n_slots++;
        }
        if (!w->h_valid[i] || w->h_goal[i].x != ag[i].goal.x || w->h_goal[i].y != ag[i].goal.y)
            heuristic(x, i, ag[i].goal);
        w->stats.plans++;
        if (!plan_robot(x, i, ag[i].pos, ag[i].goal, &sc, w->plan[i]))
            w->stats.failed++;
        w->has_plan[i] = true;
    }
    w->plan_t0 = x->time_s;
    w->planned_once = true;
    for (int i = 0; i < n; i++) {
        w->leg_goal[i] = ag[i].goal;
        w->parked[i] = ag[i].arrived;
    }
}

/* Robot i's planned centre at plan time s (seconds since the plan). */
static nspp_vec plan_at(const tb_whca *w, int i, float s)
{
    float u = s / w->unit_s;
    if (u <= 0.0f)
        return w->plan[i][0];
    if (u >= (float)W)
        return w->plan[i][W];
    const int k = (int)u;
    const float f = u - (float)k;
    return bl_add(w->plan[i][k], bl_scale(bl_sub(w->plan[i][k + 1], w->plan[i][k]), f));
}

void tb_whca_step(tb_baseline_ext *x, const tb_agent *ag, int n, float dt, nspp_wheels *out)
{
    tb_whca *w = x->whca;
    if (!w) {
        for (int i = 0; i < n; i++)
            out[i].vl = out[i].vr = 0.0f;
        return;
    }
    if (w->unit_s <= 0.0f) {
        float vmin = 1e30f;
        for (int i = 0; i < n; i++)
            vmin = fminf(vmin, ag[i].speed_px_s);
        w->unit_s = 0.5f * w->c / (TB_WHCA_SPEED_FRACTION * vmin);
    }
    bool again = !w->planned_once || x->time_s - w->plan_t0 >= (float)TB_WHCA_REPLAN * w->unit_s;
    for (int i = 0; i < n && !again; i++) {
        if (ag[i].arrived != w->parked[i] || ag[i].goal.x != w->leg_goal[i].x || ag[i].goal.y != w->leg_goal[i].y)
            again = true; /* a leg ended */
        else if (!ag[i].arrived && w->has_plan[i] && x->time_s - w->plan_t0 >= TB_WHCA_MIN_REPLAN_S &&
                 bl_len(bl_sub(ag[i].pos, plan_at(w, i, x->time_s - w->plan_t0))) > TB_WHCA_STRAY_PX)
            again = true; /* strayed off its plan */
    }
    if (again)
        replan(x, ag, n);
    const float s = x->time_s - w->plan_t0;
    for (int i = 0; i < n; i++) {
        out[i].vl = out[i].vr = 0.0f;
        if (ag[i].arrived || !w->has_plan[i])
            continue;
        /* The plan's velocity over this tick plus the error to its end, closed in
         * TB_WHCA_GAIN_S. */
        const nspp_vec p0 = plan_at(w, i, s), p1 = plan_at(w, i, s + dt);
        const nspp_vec e = bl_sub(p1, ag[i].pos);
        if (bl_len(e) < TB_WHCA_DEADBAND_PX && bl_len(bl_sub(p1, p0)) < 1e-4f)
            continue;
        nspp_vec vd = bl_add(bl_scale(bl_sub(p1, p0), 1.0f / dt), bl_scale(e, 1.0f / TB_WHCA_GAIN_S));
        if (bl_len(vd) > ag[i].speed_px_s)
            vd = bl_scale(vd, ag[i].speed_px_s / bl_len(vd));
        out[i] = tb_drive_velocity(&ag[i], vd, dt);
    }
}

bool tb_whca_plan(const tb_baseline_state *st, int i, nspp_vec *pos_out, float *unit_s, float *radius_px)
{
    if (!st->ext || !st->ext->whca || i < 0 || i >= st->n || !st->ext->whca->has_plan[i])
        return false;
    const tb_whca *w = st->ext->whca;
    memcpy(pos_out, w->plan[i], sizeof w->plan[i]);
    *unit_s = w->unit_s;
    *radius_px = st->ext->radius[st->ext->planner_of[i]] + TB_WHCA_PAD_PX;
    return true;
}

tb_whca_stats tb_whca_stats_get(const tb_baseline_state *st)
{
    tb_whca_stats z = {0, 0, 0, 0};
    return st->ext && st->ext->whca ? st->ext->whca->stats : z;
}
