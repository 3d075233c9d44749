/* The baselines' map: one library planner per robot radius on the static map (global
 * routes for SDA, ROA and ORCA), the obstacle edges ORCA constrains itself by, and the
 * ORCA obstacle half-planes (van den Berg, Guy, Lin, Manocha 2011, §5.1, from its
 * geometry). docs/baselines.md. */
#include "baselines_int.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Route following: a robot that lost sight of its next point replans at most this
 * often, s. */
#define TB_ROUTE_REPLAN_S 0.5f
#define TB_EPS 1e-6f

void tb_baseline_free(tb_baseline_state *st)
{
    tb_baseline_ext *x = st->ext;
    if (x) {
        for (int k = 0; k < x->n_radii; k++)
            free(x->planner[k]);
        free(x->edges);
        tb_whca_free(x->whca);
        free(x);
    }
    tb_baseline_reset(st, st->n);
}

int tb_baseline_set_map(tb_baseline_state *st, const tb_baseline_world *w, const float *radius_px, int n,
                        char *err, size_t err_len)
{
    tb_baseline_ext *x = calloc(1, sizeof *x);
    if (!x) {
        snprintf(err, err_len, "out of memory (baselines)");
        return -1;
    }
    x->map = *w->map;
    x->margin_px = w->margin_px;
    x->cell_px = w->cell_px;
    x->routes = w->map->n_obstacles > 0;
    st->ext = x;
    for (int i = 0; i < n; i++) {
        /* ORCA's routes are for the disk it steers (see TB_ORCA_OFFSET). */
        const float rad = radius_px[i] * (w->method == TB_METHOD_ORCA ? 1.0f + TB_ORCA_OFFSET : 1.0f);
        int k = 0;
        while (k < x->n_radii && x->radius[k] != rad)
            k++;
        if (k == x->n_radii) {
            nspp_planner_def d = nspp_planner_def_default();
            d.radius_px = rad;
            /* WHCA keeps its tracking pad from the static obstacles too. */
            d.margin_px = w->margin_px + (w->method == TB_METHOD_WHCA ? TB_WHCA_STATIC_PAD_PX : 0.0f);
            d.cell_px = w->cell_px;
            x->planner[k] = calloc(1, sizeof *x->planner[k]);
            if (!x->planner[k]) {
                snprintf(err, err_len, "out of memory (baselines)");
                tb_baseline_free(st);
                return -1;
            }
            x->radius[k] = rad;
            x->n_radii++;
            nspp_status s = nspp_planner_init(x->planner[k], &d, &x->map);
            if (s != NSPP_OK) {
                snprintf(err, err_len, "baseline route planner (radius %.1f px): %s", (double)rad,
                         nspp_status_str(s));
                tb_baseline_free(st);
                return -1;
            }
        }
        x->planner_of[i] = k;
    }
    /* ORCA's obstacle edges: every polygon edge, and the walls of a rectangular world
     * (a circular world has none: the circle benchmarks keep their results). */
    int ne = x->map.shape == NSPP_WORLD_RECT ? 4 : 0;
    for (int k = 0; k < x->map.n_obstacles; k++)
        ne += x->map.obstacles[k].n;
    x->edges = calloc((size_t)(ne > 0 ? ne : 1), sizeof *x->edges);
    if (!x->edges) {
        snprintf(err, err_len, "out of memory (baselines)");
        tb_baseline_free(st);
        return -1;
    }
    for (int k = 0; k < x->map.n_obstacles; k++) {
        const nspp_polygon *p = &x->map.obstacles[k];
        for (int j = 0; j < p->n; j++) {
            x->edges[x->n_edges].a = nspp_vec_of(p->v[j]);
            x->edges[x->n_edges].b = nspp_vec_of(p->v[(j + 1) % p->n]);
            x->n_edges++;
        }
    }
    if (x->map.shape == NSPP_WORLD_RECT) {
        const nspp_rect r = x->map.bounds;
        const nspp_vec c[4] = {bl_v((float)r.x0, (float)r.y0), bl_v((float)r.x1, (float)r.y0),
                               bl_v((float)r.x1, (float)r.y1), bl_v((float)r.x0, (float)r.y1)};
        for (int j = 0; j < 4; j++) {
            x->edges[x->n_edges].a = c[j];
            x->edges[x->n_edges].b = c[(j + 1) % 4];
            x->n_edges++;
        }
    }
    if (w->method == TB_METHOD_WHCA && tb_whca_init(x, n, err, err_len) != 0) {
        tb_baseline_free(st);
        return -1;
    }
    return 0;
}

/* ---------------------------------------------------------------- movers */
static nspp_vec mover_at(const nspp_mover_def *d, float s)
{
    for (int k = 1; k < d->n; k++) {
        const nspp_vec a = nspp_vec_of(d->path[k - 1]), b = nspp_vec_of(d->path[k]);
        const float seg = bl_len(bl_sub(b, a));
        if (s <= seg || k == d->n - 1) {
            const float t = seg > 0.0f ? fminf(1.0f, fmaxf(0.0f, s / seg)) : 0.0f;
            return bl_add(a, bl_scale(bl_sub(b, a), t));
        }
        s -= seg;
    }
    return nspp_vec_of(d->path[0]);
}

void tb_mover_advance(tb_mover *m, float dt)
{
    const nspp_vec p0 = m->pos;
    if (m->length_px <= 0.0f || m->def.speed_px_s <= 0.0f || dt <= 0.0f) {
        m->vel = bl_v(0.0f, 0.0f);
        return;
    }
    float s = m->s_px + m->dir * m->def.speed_px_s * dt;
    for (int guard = 0; guard < 64 && (s < 0.0f || s > m->length_px); guard++) {
        if (s > m->length_px) { /* reflect at the far end */
            s = 2.0f * m->length_px - s;
            m->dir = -1.0f;
        } else { /* and at the start */
            s = -s;
            m->dir = 1.0f;
        }
    }
    m->s_px = fminf(m->length_px, fmaxf(0.0f, s));
    m->pos = mover_at(&m->def, m->s_px);
    m->vel = bl_scale(bl_sub(m->pos, p0), 1.0f / dt);
}

int tb_baseline_set_movers(tb_baseline_state *st, const nspp_mover_def *defs, int n)
{
    tb_baseline_ext *x = st->ext;
    if (!x || n < 0 || n > NSPP_MAX_MOVERS)
        return -1;
    x->n_movers = n;
    for (int k = 0; k < n; k++) {
        tb_mover *m = &x->movers[k];
        memset(m, 0, sizeof *m);
        m->def = defs[k];
        for (int j = 1; j < m->def.n; j++)
            m->length_px += bl_len(bl_sub(nspp_vec_of(m->def.path[j]), nspp_vec_of(m->def.path[j - 1])));
        m->dir = 1.0f;
        m->pos = nspp_vec_of(m->def.path[0]);
    }
    return 0;
}

int tb_baseline_mover_count(const tb_baseline_state *st)
{
    return st->ext ? st->ext->n_movers : 0;
}

nspp_disk tb_baseline_mover(const tb_baseline_state *st, int k)
{
    nspp_disk d = {{0.0f, 0.0f}, 0.0f};
    if (st->ext && k >= 0 && k < st->ext->n_movers) {
        d.c = st->ext->movers[k].pos;
        d.r = st->ext->movers[k].def.radius_px;
    }
    return d;
}

const nspp_grid *tb_route_grid(const tb_baseline_ext *x, int i)
{
    return nspp_planner_grid(x->planner[x->planner_of[i]]);
}

bool tb_route_segment_free(const tb_baseline_ext *x, int i, nspp_vec a, nspp_vec b)
{
    return nspp_grid_segment_free(tb_route_grid(x, i), bl_pt(a), bl_pt(b));
}

float tb_edges_clearance(const tb_baseline_ext *x, nspp_vec a, nspp_vec b)
{
    float d = INFINITY;
    for (int e = 0; e < x->n_edges; e++)
        d = fminf(d, nspp_geom_dist_segment_segment(a, b, x->edges[e].a, x->edges[e].b));
    return d;
}

const tb_edge *tb_baseline_edges(const tb_baseline_state *st, int *n)
{
    *n = st->ext ? st->ext->n_edges : 0;
    return st->ext ? st->ext->edges : NULL;
}

const nspp_path *tb_baseline_route(const tb_baseline_state *st, int i, int *next)
{
    if (!st->ext || !st->ext->routes || i < 0 || i >= st->n || !st->ext->route[i].valid)
        return NULL;
    *next = st->ext->route[i].k;
    return &st->ext->route[i].path;
}

/* Plan robot i's route from where it is on the static map, with the robots parked at
 * their goals as disks (they are static obstacles now; a moving robot is left to the
 * method's local rule). A failed plan keeps the previous route (the robot then aims at
 * its next point regardless). */
static void route_plan(tb_baseline_ext *x, int i, const tb_agent *a, const tb_agent *all, int n, int parked)
{
    tb_route_state *r = &x->route[i];
    nspp_disk disks[NSPP_MAX_ROBOTS];
    int nd = 0;
    for (int j = 0; j < n; j++)
        if (j != i && all[j].arrived)
            disks[nd++] = (nspp_disk){all[j].pos, all[j].radius_px};
    const nspp_view view = {disks, nd, NULL};
    nspp_path path;
    r->plan_time_s = x->time_s;
    r->parked = parked;
    if (nspp_planner_plan(x->planner[x->planner_of[i]], &view, bl_pt(a->pos), bl_pt(a->goal), &path) != NSPP_OK)
        return;
    r->path = path;
    r->k = path.n > 1 ? 1 : 0;
    r->valid = true;
}

nspp_vec tb_route_target(tb_baseline_ext *x, int i, const tb_agent *a, const tb_agent *all, int n, float reach_px,
                         bool *final)
{
    *final = true;
    if (!x || !x->routes)
        return a->goal;
    tb_route_state *r = &x->route[i];
    int parked = 0;
    for (int j = 0; j < n; j++)
        parked += j != i && all[j].arrived;
    if (r->goal.x != a->goal.x || r->goal.y != a->goal.y || r->plan_time_s <= 0.0f) {
        /* New leg: a new route, and none until it is planned. */
        r->goal = a->goal;
        r->valid = false;
        route_plan(x, i, a, all, n, parked);
        if (r->plan_time_s <= 0.0f)
            r->plan_time_s = TB_EPS; /* planned (or tried) at t = 0 */
    } else if (r->valid) {
        /* Next point: the farthest in sight from here, passing the ones reached. */
        while (r->k < r->path.n - 1 &&
               (bl_len(bl_sub(nspp_vec_of(r->path.p[r->k]), a->pos)) < reach_px ||
                tb_route_segment_free(x, i, a->pos, nspp_vec_of(r->path.p[r->k + 1]))))
            r->k++;
        /* Strayed (pushed aside by the others: the next point is out of sight), or a
         * robot parked since (it may sit on the route). */
        if ((!tb_route_segment_free(x, i, a->pos, nspp_vec_of(r->path.p[r->k])) || parked != r->parked) &&
            x->time_s - r->plan_time_s >= TB_ROUTE_REPLAN_S)
            route_plan(x, i, a, all, n, parked);
    } else if (x->time_s - r->plan_time_s >= TB_ROUTE_REPLAN_S) {
        route_plan(x, i, a, all, n, parked);
    }
    if (!r->valid || r->k >= r->path.n - 1)
        return a->goal;
    *final = false;
    return nspp_vec_of(r->path.p[r->k]);
}

/* ---------------------------------------------------------------- ORCA obstacles */
static nspp_vec seg_closest(nspp_vec p, nspp_vec a, nspp_vec b)
{
    const nspp_vec ab = bl_sub(b, a);
    const float l2 = bl_dot(ab, ab);
    float t = l2 > TB_EPS ? bl_dot(bl_sub(p, a), ab) / l2 : 0.0f;
    t = t < 0.0f ? 0.0f : (t > 1.0f ? 1.0f : t);
    return bl_add(a, bl_scale(ab, t));
}

/* Tangent directions from the origin to the disk (q, R), |q| > R: *l counter-clockwise
 * of q, *r clockwise; *tl the tangent length. */
static void tangents(nspp_vec q, float R, nspp_vec *l, nspp_vec *r, float *tl)
{
    const float d = bl_len(q);
    const float s = R / d, c = sqrtf(1.0f - s * s);
    const nspp_vec u = bl_scale(q, 1.0f / d);
    *l = bl_v(u.x * c - u.y * s, u.x * s + u.y * c);
    *r = bl_v(u.x * c + u.y * s, -u.x * s + u.y * c);
    *tl = d * c;
}

/* One capsule (edge a-b relative to the disk, radius R), truncated by tau. */
static tb_halfplane obstacle_line(nspp_vec a, nspp_vec b, nspp_vec v, float R, float tau)
{
    tb_halfplane h;
    const nspp_vec c = seg_closest(bl_v(0.0f, 0.0f), a, b);
    const float dc = bl_len(c);
    if (dc <= R) {
        /* Overlapping the capsule: no velocity towards the edge. */
        nspp_vec nrm = dc > TB_EPS ? bl_scale(c, -1.0f / dc) : bl_v(-(b.y - a.y), b.x - a.x);
        if (dc <= TB_EPS)
            nrm = bl_scale(nrm, 1.0f / fmaxf(bl_len(nrm), TB_EPS));
        h.point = bl_v(0.0f, 0.0f);
        h.normal = nrm;
        return h;
    }
    /* The cone of the capsule: the leftmost and the rightmost tangent of its end disks. */
    nspp_vec la, ra, lb, rb;
    float ta, tb;
    tangents(a, R, &la, &ra, &ta);
    tangents(b, R, &lb, &rb, &tb);
    const bool left_b = bl_det(la, lb) > 0.0f, right_b = bl_det(ra, rb) < 0.0f;
    const nspp_vec lft = left_b ? lb : la, rgt = right_b ? rb : ra;
    const float t_l = (left_b ? tb : ta) / tau, t_r = (right_b ? tb : ta) / tau;
    const float inv_tau = 1.0f / tau;
    float best = INFINITY;
    /* Left leg beyond its tangent point; outward normal counter-clockwise of it. */
    {
        const float t = fmaxf(bl_dot(v, lft), t_l);
        const nspp_vec w = bl_scale(lft, t);
        const float d = bl_len(bl_sub(v, w));
        if (d < best) {
            best = d;
            h.point = w;
            h.normal = bl_v(-lft.y, lft.x);
        }
    }
    /* Right leg; outward normal clockwise of it. */
    {
        const float t = fmaxf(bl_dot(v, rgt), t_r);
        const nspp_vec w = bl_scale(rgt, t);
        const float d = bl_len(bl_sub(v, w));
        if (d < best) {
            best = d;
            h.point = w;
            h.normal = bl_v(rgt.y, -rgt.x);
        }
    }
    /* Front of the cut-off capsule (the part seen from the origin). */
    {
        const nspp_vec q0 = seg_closest(v, bl_scale(a, inv_tau), bl_scale(b, inv_tau));
        nspp_vec dir = bl_sub(v, q0);
        float dl = bl_len(dir);
        if (dl < TB_EPS) {
            dir = bl_scale(q0, -1.0f);
            dl = bl_len(dir);
        }
        const nspp_vec nrm = bl_scale(dir, 1.0f / dl);
        const nspp_vec w = bl_add(q0, bl_scale(nrm, R * inv_tau));
        const float d = bl_len(bl_sub(v, w));
        if (bl_dot(w, nrm) < 0.0f && d < best) {
            h.point = w;
            h.normal = nrm;
        }
    }
    return h;
}

int tb_orca_obstacle_halfplanes(nspp_vec pos, nspp_vec vel, float radius_px, float vmax, float tau_s,
                                const tb_edge *edges, int n_edges, tb_halfplane *out, int max_out)
{
    int idx[TB_ORCA_MAX_OBST_LINES];
    float dist[TB_ORCA_MAX_OBST_LINES];
    int m = 0;
    const float reach = vmax * tau_s + radius_px;
    if (max_out > TB_ORCA_MAX_OBST_LINES)
        max_out = TB_ORCA_MAX_OBST_LINES;
    for (int e = 0; e < n_edges; e++) {
        const nspp_vec a = bl_sub(edges[e].a, pos), b = bl_sub(edges[e].b, pos);
        if (bl_len(bl_sub(b, a)) < TB_EPS)
            continue;
        const float d = bl_len(seg_closest(bl_v(0.0f, 0.0f), a, b));
        if (d > reach)
            continue;
        /* Keep the max_out nearest, in order (insertion). */
        int k = m < max_out ? m++ : max_out;
        if (k == max_out && d >= dist[max_out - 1])
            continue;
        if (k == max_out)
            k = max_out - 1;
        while (k > 0 && dist[k - 1] > d) {
            dist[k] = dist[k - 1];
            idx[k] = idx[k - 1];
            k--;
        }
        dist[k] = d;
        idx[k] = e;
    }
    for (int k = 0; k < m; k++) {
        const tb_edge *e = &edges[idx[k]];
        out[k] = obstacle_line(bl_sub(e->a, pos), bl_sub(e->b, pos), vel, radius_px, tau_s);
    }
    return m;
}
