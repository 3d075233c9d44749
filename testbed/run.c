/* The single-run loop: scenario -> one agent per robot on a simulated bus (or a baseline)
 * + Box2D, metrics, frames. */
#include "run.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include <nspp/fleet.h>

#include "bus.h"
#include <nspp/geom.h>
#include <nspp/planner.h>

#include "anim.h"
#include "events.h"
#include "render.h"

#define TB_PI_F 3.14159265358979323846f
/* Baselines: a leg ends this close to its goal (the fleet's default arrive tolerance). */
#define TB_BASELINE_ARRIVE_PX 2.0f
/* A trail point is recorded when the robot moved this far since the last one, px. */
#define TB_TRAIL_STEP_PX 1.0f
/* A run stops early when no unfinished robot moved more than TB_STALL_PX and no leg
 * ended during TB_STALL_S of simulated time (the fleet would wait forever). */
#define TB_STALL_S 60.0f
#define TB_STALL_PX 2.0f

tb_run_opts tb_run_opts_default(void)
{
    tb_run_opts o;
    memset(&o, 0, sizeof o);
    o.every = 10;
    o.method = -1;
    return o;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---------------------------------------------------------------- growable arrays */

typedef struct vec_buf {
    nspp_vec *v;
    int n, cap;
} vec_buf;

static int vec_push(vec_buf *b, nspp_vec p)
{
    if (b->n == b->cap) {
        const int cap = b->cap ? 2 * b->cap : 256;
        nspp_vec *v = realloc(b->v, sizeof *v * (size_t)cap);
        if (!v)
            return -1;
        b->v = v;
        b->cap = cap;
    }
    b->v[b->n++] = p;
    return 0;
}

typedef struct plan_timer {
    double *t;      /* per-plan durations, s */
    long n, cap;
    double start;   /* start of the plan in progress */
    double floor_s; /* start of the current fleet step: a plan never starts before it */
    int in_plan;
} plan_timer;

/* Planner phase hook: a plan spans its first phase to NSPP_PHASE_DONE. A plan that
 * reports only DONE (nothing to build) is timed from the end of the previous plan or
 * the start of the fleet step, an upper bound. */
static void plan_hook(void *ctx, nspp_planner_phase phase)
{
    plan_timer *pt = ctx;
    const double t = now_s();
    if (phase != NSPP_PHASE_DONE) {
        if (!pt->in_plan) {
            pt->in_plan = 1;
            pt->start = t;
        }
        return;
    }
    const double start = pt->in_plan ? pt->start : pt->floor_s;
    pt->in_plan = 0;
    pt->floor_s = t;
    if (pt->n == pt->cap) {
        const long cap = pt->cap ? 2 * pt->cap : 4096;
        double *v = realloc(pt->t, sizeof *v * (size_t)cap);
        if (!v)
            return;
        pt->t = v;
        pt->cap = cap;
    }
    pt->t[pt->n++] = t - start;
}

static int cmp_double(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* ---------------------------------------------------------------- geometry metrics */

static float boundary_gap(const tb_scenario *sc, nspp_vec q, float r)
{
    if (sc->circle) {
        const float R = 0.5f * (float)(sc->width_px < sc->height_px ? sc->width_px : sc->height_px);
        return R - hypotf(q.x - 0.5f * (float)sc->width_px, q.y - 0.5f * (float)sc->height_px) - r;
    }
    float d = q.x;
    d = fminf(d, q.y);
    d = fminf(d, (float)sc->width_px - q.x);
    d = fminf(d, (float)sc->height_px - q.y);
    return d - r;
}

static void clearances(const tb_scenario *sc, const nspp_vec *pos, const float *rad, int n, const nspp_disk *movers,
                       int nm, float *rr, float *ro)
{
    for (int i = 0; i < n; i++) {
        for (int j = i + 1; j < n; j++) {
            const float g = hypotf(pos[i].x - pos[j].x, pos[i].y - pos[j].y) - rad[i] - rad[j];
            if (g < *rr)
                *rr = g;
        }
        float g = boundary_gap(sc, pos[i], rad[i]);
        for (int k = 0; k < sc->n_obstacles; k++) {
            const tb_obstacle_spec *o = &sc->obstacles[k];
            float d = nspp_geom_dist_point_polygon(pos[i], o->v, o->n);
            if (d <= 0.0f) /* centre inside: negative depth is not computed, call it -r */
                d = 0.0f;
            g = fminf(g, d - rad[i]);
        }
        for (int k = 0; k < nm; k++)
            g = fminf(g, hypotf(pos[i].x - movers[k].c.x, pos[i].y - movers[k].c.y) - rad[i] - movers[k].r);
        if (g < *ro)
            *ro = g;
    }
}

/* ---------------------------------------------------------------- the run */

typedef struct run_state {
    const tb_scenario *sc;
    tb_run_opts o;
    tb_result *res;
    tb_method method;
    int n;
    int order[NSPP_MAX_ROBOTS];     /* index into sc->robots, priority order */
    nspp_polygon polys[NSPP_MAX_OBSTACLES];
    nspp_map map;
    nspp_robot_def rdefs[NSPP_MAX_ROBOTS];
    nspp_mover_def mdefs[NSPP_MAX_MOVERS];
    nspp_agent *agents;             /* nspp only: one per robot, priority order */
    nspp_agent_def adef;            /* the tunables every agent shares (robot unset) */
    tb_bus bus;                     /* nspp: the radio between the agents */
    int faulty;                     /* nspp with faults: the sensor/actuator model and a faulty bus */
    tb_fault_sim fsim;
    nspp_vec est_pos[NSPP_MAX_ROBOTS];  /* own pose estimates (faulty); else the truth */
    float est_heading[NSPP_MAX_ROBOTS];
    int n_movers;                   /* nspp: scripted movers, observed by every agent */
    nspp_mover movers[NSPP_MAX_MOVERS];
    nspp_agent_mover observed[NSPP_MAX_MOVERS];
    tb_baseline_state bst;          /* baselines */
    int legs_done[NSPP_MAX_ROBOTS]; /* baselines: leg bookkeeping here */
    int legs_total[NSPP_MAX_ROBOTS];
    nspp_vec leg_goal[NSPP_MAX_ROBOTS];
    tb_physics *ph;
    nspp_vec pos[NSPP_MAX_ROBOTS];
    float heading[NSPP_MAX_ROBOTS];
    float rad[NSPP_MAX_ROBOTS];
    vec_buf trail[NSPP_MAX_ROBOTS];
    plan_timer pt;
    tb_renderer *rd;
    nspp_planner *view_planner;     /* frames: GVD of the chosen robot */
    int view_index;                 /* -1: none */
    nspp_vec *gvd_edges;
    nspp_vec *nav;
    float time_s;
    tb_events *ev;                  /* event log and the summary's wait bookkeeping */
    tb_anim *anim;                  /* --anim */
    int legs_seen[NSPP_MAX_ROBOTS];   /* legs finished at the last note_legs */
    float leg_from[NSPP_MAX_ROBOTS];  /* length_px when the current leg began */
} run_state;

static int robot_arrived(const run_state *s, int i)
{
    if (s->agents)
        return s->agents[i].legs_done >= s->agents[i].legs_total;
    return s->legs_done[i] >= s->legs_total[i];
}

static int legs_of(const run_state *s, int i)
{
    return s->agents ? s->agents[i].legs_done : s->legs_done[i];
}

/* Record the length of every leg that ended since the last call. */
static void note_legs(run_state *s)
{
    for (int i = 0; i < s->n; i++) {
        const int legs = legs_of(s, i);
        tb_robot_result *rr = &s->res->robots[i];
        for (; s->legs_seen[i] < legs; s->legs_seen[i]++) {
            if (rr->n_legs < TB_LEGS_MAX)
                rr->leg_len_px[rr->n_legs++] = rr->length_px - s->leg_from[i];
            s->leg_from[i] = rr->length_px;
        }
    }
}

static void set_error(tb_result *res, const char *fmt, const char *a, const char *b)
{
    snprintf(res->error, sizeof res->error, fmt, a, b);
}

/* "sites: 824 needed, NSPP_MAX_SITES 512" from the capacity info of an agent's planner
 * (nspp_planner_capacity); "" when it has none. */
static void capacity_text(const nspp_agent *a, char *buf, size_t size)
{
    buf[0] = '\0';
    const nspp_capacity_info *c = nspp_planner_capacity(&a->planner);
    if (c->limit != NSPP_LIMIT_NONE)
        snprintf(buf, size, "%s: %s%lld needed, %s %ld", nspp_limit_what(c->limit), c->at_least ? "at least " : "",
                 (long long)c->needed, nspp_limit_name(c->limit), nspp_limit_value(c->limit));
}

static int mkdir_p(const char *dir)
{
    char tmp[1024];
    snprintf(tmp, sizeof tmp, "%s", dir);
    for (char *p = tmp + 1; *p; p++) {
        if (*p != '/')
            continue;
        *p = '\0';
        if (mkdir(tmp, 0777) != 0 && errno != EEXIST)
            return -1;
        *p = '/';
    }
    if (mkdir(tmp, 0777) != 0 && errno != EEXIST)
        return -1;
    struct stat st;
    return stat(tmp, &st) == 0 && S_ISDIR(st.st_mode) ? 0 : -1;
}

static void draw_frame(run_state *s, int final_picture, const char *file)
{
    const tb_scenario *sc = s->sc;
    tb_frame_robot fr[NSPP_MAX_ROBOTS];
    nspp_disk movers[NSPP_MAX_MOVERS];
    nspp_disk vdisks[NSPP_MAX_DISKS];
    memset(fr, 0, sizeof fr);
    int nm = 0;
    if (s->agents) {
        nm = s->n_movers;
        for (int k = 0; k < nm; k++) {
            movers[k].c = s->movers[k].pos;
            movers[k].r = s->movers[k].def.radius_px;
        }
    } else {
        nm = tb_baseline_mover_count(&s->bst);
        for (int k = 0; k < nm; k++)
            movers[k] = tb_baseline_mover(&s->bst, k);
    }
    for (int i = 0; i < s->n; i++) {
        const tb_robot_spec *rs = &sc->robots[s->order[i]];
        tb_frame_robot *b = &fr[i];
        b->pos = s->pos[i];
        b->heading_rad = s->heading[i];
        b->radius_px = rs->radius_px;
        b->number = rs->priority;
        b->trail = s->trail[i].v;
        b->trail_n = s->trail[i].n;
        b->arrived = robot_arrived(s, i);
        if (s->agents) {
            const nspp_agent *r = &s->agents[i];
            b->goal = r->leg_goal;
            b->path = r->path.p;
            b->path_n = r->path.n;
            b->waiting = r->state == NSPP_ROBOT_WAIT_SECTOR || r->state == NSPP_ROBOT_WAIT_ROUTE;
            b->sector_r_px = r->def.avoid.sector_h * rs->radius_px;
            b->sector_half_rad = r->def.avoid.sector_deg * TB_PI_F / 180.0f;
        } else {
            b->goal = s->leg_goal[i];
        }
        if (final_picture) { /* Fig. 9d: trajectories between start and goal */
            b->goal = rs->goal;
            b->start = rs->start;
            b->show_start = 1;
            b->waiting = 0;
        }
    }
    tb_frame f;
    memset(&f, 0, sizeof f);
    f.robots = fr;
    f.n_robots = s->n;
    f.movers = movers;
    f.n_movers = nm;
    f.collisions = s->res->collisions.robot_robot + s->res->collisions.robot_obstacle;
    f.time_s = s->time_s;
    f.final_picture = final_picture;
    if (!final_picture && s->agents && s->view_planner && s->view_index >= 0) {
        const int vi = s->view_index;
        const nspp_agent *r = &s->agents[vi];
        int nd = nspp_agent_view(r, vdisks, NSPP_MAX_DISKS); /* what it heard and saw */
        if (nd > NSPP_MAX_DISKS)
            nd = NSPP_MAX_DISKS;
        nspp_view view = {vdisks, nd, NULL};
        nspp_path path;
        const nspp_point st = {(int32_t)lrintf(r->pos.x), (int32_t)lrintf(r->pos.y)};
        const nspp_point gl = {(int32_t)lrintf(r->leg_goal.x), (int32_t)lrintf(r->leg_goal.y)};
        nspp_planner_plan(s->view_planner, &view, st, gl, &path); /* status irrelevant: display only */
        const nspp_planner_stats *ps = nspp_planner_stats_get(s->view_planner);
        const nspp_graph *g = nspp_planner_gvd(s->view_planner);
        int ne = 0, nn = 0;
        for (int e = 0; e < ps->n_kept && e < g->n_links; e++) {
            s->gvd_edges[2 * ne] = nspp_vec_of(g->pt[g->link[e][0]]);
            s->gvd_edges[2 * ne + 1] = nspp_vec_of(g->pt[g->link[e][1]]);
            ne++;
        }
        for (int k = 0; k < ps->n_vertices && k < g->n_nodes; k++)
            if (nspp_planner_is_nav(s->view_planner, k))
                s->nav[nn++] = nspp_vec_of(g->pt[k]);
        f.view_number = sc->robots[s->order[vi]].priority;
        f.gvd_edges = s->gvd_edges;
        f.n_gvd_edges = ne;
        f.nav = s->nav;
        f.n_nav = nn;
        f.view_disks = vdisks;
        f.n_view_disks = nd;
        f.view_dilate_px = s->rad[vi] + sc->nspp.margin_px;
    }
    tb_render_frame(s->rd, &f);
    if (s->o.frames_dir && tb_render_write_png(s->rd, file) == 0)
        s->res->frames++;
    if (s->anim && !final_picture)
        tb_anim_add(s->anim, tb_render_pixels(s->rd, NULL, NULL));
}

/* s->order: the scenario's robots by ascending priority number, as the fleet orders
 * them (insertion sort: n <= NSPP_MAX_ROBOTS); sets s->n. */
static void sort_by_priority(run_state *s)
{
    const tb_scenario *sc = s->sc;
    s->n = sc->n_robots;
    for (int i = 0; i < s->n; i++)
        s->order[i] = i;
    for (int i = 1; i < s->n; i++)
        for (int j = i; j > 0 && sc->robots[s->order[j]].priority < sc->robots[s->order[j - 1]].priority; j--) {
            const int t = s->order[j];
            s->order[j] = s->order[j - 1];
            s->order[j - 1] = t;
        }
}

static int setup_nspp(run_state *s)
{
    const tb_scenario *sc = s->sc;
    nspp_agent_def def = nspp_agent_def_default();
    for (int k = 0; k < sc->n_obstacles; k++) {
        s->polys[k].v = sc->obstacles[k].v;
        s->polys[k].n = sc->obstacles[k].n;
    }
    s->map.bounds = (nspp_rect){0, 0, sc->width_px, sc->height_px};
    s->map.shape = sc->circle ? NSPP_WORLD_CIRCLE : NSPP_WORLD_RECT;
    s->map.obstacles = s->polys;
    s->map.n_obstacles = sc->n_obstacles;
    if (sc->n_robots > NSPP_MAX_ROBOTS || sc->n_movers > NSPP_MAX_MOVERS) {
        char what[120];
        if (sc->n_robots > NSPP_MAX_ROBOTS)
            snprintf(what, sizeof what, "%s (robots: %d needed, NSPP_MAX_ROBOTS %d)", nspp_status_str(NSPP_ERR_CAPACITY),
                     sc->n_robots, NSPP_MAX_ROBOTS);
        else
            snprintf(what, sizeof what, "%s (moving obstacles: %d needed, NSPP_MAX_MOVERS %d)",
                     nspp_status_str(NSPP_ERR_CAPACITY), sc->n_movers, NSPP_MAX_MOVERS);
        set_error(s->res, "%s: rejected: %s", sc->file, what);
        return 2;
    }
    sort_by_priority(s);
    for (int i = 0; i < s->n; i++) {
        const tb_robot_spec *r = &sc->robots[s->order[i]];
        nspp_robot_def *d = &s->rdefs[i];
        memset(d, 0, sizeof *d);
        d->priority = r->priority;
        d->radius_px = r->radius_px;
        d->start = r->start;
        d->goal = r->goal;
        d->heading_rad = r->heading_deg * TB_PI_F / 180.0f;
        d->speed_px_s = r->speed_px_s;
        d->round_trips = r->round_trips;
    }
    s->n_movers = sc->n_movers;
    for (int k = 0; k < sc->n_movers; k++) {
        nspp_mover_def *m = &s->mdefs[k];
        memset(m, 0, sizeof *m);
        m->radius_px = sc->movers[k].radius_px;
        m->path = sc->movers[k].path;
        m->n = sc->movers[k].n;
        m->speed_px_s = sc->movers[k].speed_px_s;
        const nspp_status ms = nspp_mover_init(&s->movers[k], m);
        if (ms != NSPP_OK) {
            set_error(s->res, "%s: rejected by nspp_mover_init: %s", sc->file, nspp_status_str(ms));
            return 2;
        }
    }
    /* Fields absent from the file keep the library's defaults. */
    if (sc->nspp.set.margin)
        def.planner.margin_px = sc->nspp.margin_px;
    if (sc->nspp.set.cell)
        def.planner.cell_px = sc->nspp.cell_px;
    if (sc->nspp.set.sector_h)
        def.avoid.sector_h = sc->nspp.sector_h;
    if (sc->nspp.set.sector_deg)
        def.avoid.sector_deg = sc->nspp.sector_deg;
    if (sc->nspp.set.edge_spacing)
        def.planner.edge_spacing_px = sc->nspp.edge_spacing_px;
    if (sc->nspp.set.boundary_spacing)
        def.planner.boundary_spacing_px = sc->nspp.boundary_spacing_px;
    if (sc->nspp.set.window)
        def.planner.window_px = sc->nspp.window_px;
    if (sc->nspp.set.paper_strict) {
        def.paper_strict = sc->nspp.paper_strict != 0;
        def.planner.paper_strict = sc->nspp.paper_strict != 0;
    }
    /* Faults: the agents assume the bounds of what is injected (docs/faults.md). Each
     * coordinate's noise is truncated at 3 sigma, so the position error is below
     * 3 sigma sqrt(2). */
    const tb_faults *fl = &sc->faults;
    s->faulty = !tb_faults_none(fl);
    if (s->faulty) {
        def.pose_error_px = 3.0f * 1.41421356f * fl->pose_noise_px;
        def.heading_error_rad = 3.0f * fl->heading_noise_rad;
        def.pose_latency_s = fl->pose_latency_s;
        def.max_msg_age_s = 0.5f + fl->latency_s;
        /* Steer while driving: a wheel-gain error corrected every tick, not by turns in
         * place that translate; half the error a tick when the heading bound is wider
         * than the switch band, which halves the noise passed to the wheels
         * (docs/faults.md#steer). */
        def.control.alpha_drive_rad = 0.35f;
        def.control.tick_gain = def.heading_error_rad > 0.05f ? 0.5f : 1.0f;
    }
    def.planner.phase_hook = plan_hook;
    def.planner.hook_ctx = &s->pt;
    s->adef = def;

    s->agents = calloc((size_t)(s->n > 0 ? s->n : 1), sizeof *s->agents);
    if (!s->agents) {
        set_error(s->res, "%s: out of memory%s", sc->file, "");
        return 3;
    }
    for (int i = 0; i < s->n; i++) {
        nspp_agent_def ad = def;
        ad.robot = s->rdefs[i];
        const nspp_status st = nspp_agent_init(&s->agents[i], &ad, &s->map);
        if (st != NSPP_OK) {
            /* A capacity names its limit and count (the planner's, docs/scale.md): the
             * same for every robot of a radius; anything else names the robot. */
            char why[160], what[220];
            if (st == NSPP_ERR_CAPACITY)
                capacity_text(&s->agents[i], why, sizeof why);
            else
                why[0] = '\0';
            if (why[0])
                snprintf(what, sizeof what, "%s (%s)", nspp_status_str(st), why);
            else
                snprintf(what, sizeof what, "%s (robot %d)", nspp_status_str(st), ad.robot.priority);
            set_error(s->res, "%s: rejected by nspp_agent_init: %s", sc->file, what);
            return 2;
        }
        s->pos[i] = s->agents[i].pos;
        s->heading[i] = s->agents[i].heading_rad;
    }
    tb_bus_init(&s->bus);
    for (int i = 0; i < s->n; i++) {
        s->est_pos[i] = s->pos[i];
        s->est_heading[i] = s->heading[i];
    }
    if (s->faulty) {
        int prio[NSPP_MAX_ROBOTS];
        for (int i = 0; i < s->n; i++)
            prio[i] = s->rdefs[i].priority;
        if (tb_fault_sim_init(&s->fsim, fl, prio, s->pos, s->heading, s->n, sc->tick_s) != 0 ||
            tb_bus_faulty(&s->bus, &s->fsim, s->n, sc->tick_s) != 0) {
            set_error(s->res, "%s: out of memory%s", sc->file, " (faults)");
            return 3;
        }
    }
    if (tb_bus_exchange(&s->bus, s->agents, s->n, 0.0f) != 0) {
        set_error(s->res, "%s: rejected: a robot's message does not fit the wire format%s", sc->file, "");
        return 2;
    }
    return 0;
}

/* One tick of every robot's agent: the movers walk and are observed, everyone hears
 * everyone's present pose, every agent steps on what it heard, the new states go out and
 * each agent applies the waiting-chain rule with them (as nspp_fleet_step). */
static nspp_status tick_nspp(run_state *s, float dt, nspp_wheels *w)
{
    nspp_status worst = NSPP_OK;
    for (int k = 0; k < s->n_movers; k++) {
        nspp_mover_advance(&s->movers[k], dt);
        s->observed[k] = nspp_mover_observe(&s->movers[k]);
    }
    if (tb_bus_exchange(&s->bus, s->agents, s->n, s->time_s) != 0)
        worst = NSPP_ERR_INVALID;
    for (int i = 0; i < s->n; i++) {
        nspp_agent_input in;
        in.time_s = s->time_s;
        in.dt_s = dt;
        in.pos = s->est_pos[i];
        in.heading_rad = s->est_heading[i];
        in.movers = s->observed;
        in.n_movers = s->n_movers;
        const nspp_status st = nspp_agent_step(&s->agents[i], &in, &w[i]);
        if (st != NSPP_OK && worst == NSPP_OK)
            worst = st;
        if (st == NSPP_ERR_CAPACITY)
            capacity_text(&s->agents[i], s->res->capacity_detail, sizeof s->res->capacity_detail);
    }
    if (tb_bus_exchange(&s->bus, s->agents, s->n, s->time_s) != 0)
        worst = NSPP_ERR_INVALID;
    for (int i = 0; i < s->n; i++)
        nspp_agent_resolve_chains(&s->agents[i]);
    if (s->faulty)
        for (int i = 0; i < s->n; i++)
            w[i] = tb_fault_sim_wheels(&s->fsim, i, w[i], s->time_s);
    return worst;
}

static int setup_baseline(run_state *s)
{
    const tb_scenario *sc = s->sc;
    sort_by_priority(s);
    for (int i = 0; i < s->n; i++) {
        const tb_robot_spec *r = &sc->robots[s->order[i]];
        s->pos[i] = r->start;
        s->heading[i] = r->heading_deg * TB_PI_F / 180.0f;
        s->legs_total[i] = r->round_trips > 0 ? 2 * r->round_trips : 1;
        s->leg_goal[i] = r->goal;
    }
    tb_baseline_reset(&s->bst, s->n);
    /* The static map for the baselines' routes, ORCA's obstacle lines and WHCA's grid. */
    for (int k = 0; k < sc->n_obstacles; k++)
        s->polys[k] = (nspp_polygon){sc->obstacles[k].v, sc->obstacles[k].n};
    s->map = (nspp_map){{0, 0, sc->width_px, sc->height_px}, sc->circle ? NSPP_WORLD_CIRCLE : NSPP_WORLD_RECT,
                        s->polys, sc->n_obstacles};
    float rad[NSPP_MAX_ROBOTS];
    for (int i = 0; i < s->n; i++)
        rad[i] = sc->robots[s->order[i]].radius_px;
    const nspp_planner_def pd = nspp_planner_def_default();
    const tb_baseline_world bw = {&s->map, sc->nspp.set.margin ? sc->nspp.margin_px : pd.margin_px,
                                  sc->nspp.set.cell ? sc->nspp.cell_px : pd.cell_px, s->method};
    char err[200];
    if (tb_baseline_set_map(&s->bst, &bw, rad, s->n, err, sizeof err) != 0) {
        set_error(s->res, "%s: %s", sc->file, err);
        return 2;
    }
    for (int k = 0; k < sc->n_movers; k++)
        s->mdefs[k] = (nspp_mover_def){sc->movers[k].radius_px, sc->movers[k].path, sc->movers[k].n,
                                       sc->movers[k].speed_px_s};
    if (tb_baseline_set_movers(&s->bst, s->mdefs, sc->n_movers) != 0) {
        set_error(s->res, "%s: %s", sc->file, "more moving obstacles than NSPP_MAX_MOVERS");
        return 2;
    }
    return 0;
}

static int tick_baseline(run_state *s, float dt, nspp_wheels *w)
{
    const tb_scenario *sc = s->sc;
    tb_agent ag[NSPP_MAX_ROBOTS];
    for (int i = 0; i < s->n; i++) {
        const tb_robot_spec *r = &sc->robots[s->order[i]];
        /* Leg bookkeeping: arrival, then the way back for round trips. */
        if (s->legs_done[i] < s->legs_total[i] &&
            hypotf(s->pos[i].x - s->leg_goal[i].x, s->pos[i].y - s->leg_goal[i].y) <= TB_BASELINE_ARRIVE_PX) {
            s->legs_done[i]++;
            if (s->legs_done[i] < s->legs_total[i])
                s->leg_goal[i] = (s->legs_done[i] % 2) ? r->start : r->goal;
        }
        ag[i].pos = s->pos[i];
        ag[i].heading_rad = s->heading[i];
        ag[i].vel = tb_physics_robot_vel(s->ph, i);
        ag[i].radius_px = r->radius_px;
        ag[i].speed_px_s = r->speed_px_s;
        ag[i].goal = s->leg_goal[i];
        ag[i].priority = r->priority;
        ag[i].arrived = s->legs_done[i] >= s->legs_total[i];
    }
    tb_baseline_step(s->method, &s->bst, ag, s->n, dt, w);
    return 0;
}

static void free_state(run_state *s)
{
    for (int i = 0; i < NSPP_MAX_ROBOTS; i++)
        free(s->trail[i].v);
    free(s->pt.t);
    free(s->agents);
    tb_bus_free(&s->bus);
    tb_fault_sim_free(&s->fsim);
    free(s->view_planner);
    free(s->gvd_edges);
    free(s->nav);
    tb_baseline_free(&s->bst);
    tb_render_free(s->rd);
    tb_physics_free(s->ph);
    tb_events_close(s->ev);
    char err[256];
    tb_anim_close(s->anim, err, sizeof err);
}

int tb_run(const tb_scenario *sc, const tb_run_opts *opts, tb_result *res)
{
    run_state *s = calloc(1, sizeof *s);
    memset(res, 0, sizeof *res);
    if (!s) {
        snprintf(res->error, sizeof res->error, "%s: out of memory", sc->file);
        fprintf(stderr, "%s\n", res->error);
        return 3;
    }
    s->sc = sc;
    s->o = opts ? *opts : tb_run_opts_default();
    if (s->o.every < 1)
        s->o.every = 1;
    s->res = res;
    s->method = s->o.method >= 0 ? (tb_method)s->o.method : sc->method;
    s->view_index = -1;
    snprintf(res->name, sizeof res->name, "%s", sc->name);
    res->method = s->method;
    res->min_clear_rr_px = INFINITY;
    res->min_clear_ro_px = INFINITY;
    for (int i = 0; i < NSPP_MAX_ROBOTS; i++)
        res->robots[i].arrive_err_px = -1.0f;
    tb_faults_describe(&sc->faults, res->faults, sizeof res->faults);
    const int steps = s->o.steps > 0 ? s->o.steps : sc->steps;
    res->steps_max = steps;
    const float dt = sc->tick_s;
    int rc = 0;

    if (s->method == TB_METHOD_NSPP) {
        rc = setup_nspp(s);
    } else {
        rc = setup_baseline(s);
    }
    if (rc) {
        fprintf(stderr, "%s\n", res->error);
        free_state(s);
        free(s);
        return rc;
    }
    s->ph = tb_physics_new((float)sc->width_px, (float)sc->height_px, sc->circle);
    if (!s->ph) {
        snprintf(res->error, sizeof res->error, "%s: out of memory (physics)", sc->file);
        rc = 3;
        goto out;
    }
    for (int k = 0; k < sc->n_obstacles; k++)
        if (tb_physics_add_obstacle(s->ph, sc->obstacles[k].v, sc->obstacles[k].n) < 0 && !s->o.quiet)
            fprintf(stderr, "%s: warning: $.obstacles[%d] could not be decomposed; using its edges\n", sc->file, k);
    for (int i = 0; i < s->n; i++) {
        s->rad[i] = sc->robots[s->order[i]].radius_px;
        tb_physics_add_robot(s->ph, s->pos[i], s->heading[i], s->rad[i]);
        vec_push(&s->trail[i], s->pos[i]);
    }
    if (s->agents)
        for (int k = 0; k < s->n_movers; k++)
            tb_physics_add_mover(s->ph, s->movers[k].pos, s->movers[k].def.radius_px);
    else
        for (int k = 0; k < tb_baseline_mover_count(&s->bst); k++) {
            const nspp_disk d = tb_baseline_mover(&s->bst, k);
            tb_physics_add_mover(s->ph, d.c, d.r);
        }

    /* The event log (docs/events.md); its bookkeeping also feeds the summary. */
    {
        int prio[NSPP_MAX_ROBOTS];
        for (int i = 0; i < s->n; i++)
            prio[i] = sc->robots[s->order[i]].priority;
        s->ev = tb_events_new(s->o.events_path, prio, s->n);
        if (!s->ev) {
            snprintf(res->error, sizeof res->error, "%s: cannot create: %s", s->o.events_path ? s->o.events_path : "events",
                     strerror(errno));
            rc = 3;
            goto out;
        }
    }
    /* Frames: the directory, a renderer and the view robot's own planner. */
    if (s->o.frames_dir || s->o.anim_path) {
        if (s->o.frames_dir && mkdir_p(s->o.frames_dir) != 0) {
            snprintf(res->error, sizeof res->error, "%s: cannot create the directory: %s", s->o.frames_dir,
                     strerror(errno));
            rc = 3;
            goto out;
        }
        char err[256];
        const float dil = (s->n > 0 ? s->rad[0] : 20.0f) + sc->nspp.margin_px;
        s->rd = tb_render_new(sc, dil, err, sizeof err);
        if (!s->rd) {
            snprintf(res->error, sizeof res->error, "%s: %s", s->o.frames_dir ? s->o.frames_dir : s->o.anim_path, err);
            rc = 3;
            goto out;
        }
        if (s->o.anim_path) {
            int w, h;
            tb_render_pixels(s->rd, &w, &h);
            s->anim = tb_anim_new(s->o.anim_path, w, h, (float)s->o.every * dt, err, sizeof err);
            if (!s->anim) {
                snprintf(res->error, sizeof res->error, "%s", err);
                rc = 3;
                goto out;
            }
        }
        if (s->agents && s->o.view >= 0) {
            int want = s->o.view;
            if (want == 0)
                want = s->n >= 2 ? sc->robots[s->order[1]].priority : sc->robots[s->order[0]].priority;
            for (int i = 0; i < s->n; i++)
                if (sc->robots[s->order[i]].priority == want)
                    s->view_index = i;
            if (s->view_index < 0 && !s->o.quiet)
                fprintf(stderr, "%s: warning: --view %d: no robot has that priority\n", sc->file, want);
        }
        if (s->view_index >= 0) {
            s->view_planner = calloc(1, sizeof *s->view_planner);
            s->gvd_edges = malloc(sizeof(nspp_vec) * 2 * NSPP_GRAPH_MAX_LINKS);
            s->nav = malloc(sizeof(nspp_vec) * NSPP_GRAPH_MAX_NODES);
            nspp_planner_def pd = s->adef.planner;
            pd.radius_px = s->rad[s->view_index];
            pd.phase_hook = NULL;
            pd.hook_ctx = NULL;
            pd.paper_strict = true; /* always build the diagram, even when the straight segment is free */
            if (!s->view_planner || !s->gvd_edges || !s->nav ||
                nspp_planner_init(s->view_planner, &pd, &s->map) != NSPP_OK) {
                free(s->view_planner);
                s->view_planner = NULL;
                s->view_index = -1;
            }
        }
    }

    const double wall0 = now_s();
    double step_sum = 0.0;
    nspp_wheels w[NSPP_MAX_ROBOTS];
    float arrival[NSPP_MAX_ROBOTS];
    for (int i = 0; i < NSPP_MAX_ROBOTS; i++)
        arrival[i] = -1.0f;
    nspp_vec stall_pos[NSPP_MAX_ROBOTS];
    int stall_legs = -1;
    float stall_t0 = 0.0f;
    memcpy(stall_pos, s->pos, sizeof stall_pos);
    int t = 0;
    for (; t < steps; t++) {
        if (s->rd && t % s->o.every == 0) {
            char file[1100];
            snprintf(file, sizeof file, "%s/frame_%06d.png", s->o.frames_dir ? s->o.frames_dir : ".", t);
            draw_frame(s, 0, file);
        }
        const double t0 = now_s();
        if (s->agents) {
            s->pt.floor_s = t0;
            s->pt.in_plan = 0;
            const nspp_status st = tick_nspp(s, dt, w);
            if (st == NSPP_ERR_CAPACITY) {
                res->capacity_warnings++;
            } else if (st != NSPP_OK) {
                snprintf(res->error, sizeof res->error, "%s: nspp_agent_step: %s", sc->file, nspp_status_str(st));
                break;
            }
        } else {
            tick_baseline(s, dt, w);
        }
        step_sum += now_s() - t0;
        note_legs(s);
        if (s->agents)
            tb_events_agents(s->ev, t, s->time_s, s->agents, s->n);
        else
            for (int i = 0; i < s->n; i++) {
                const tb_ev_robot e = {.priority = sc->robots[s->order[i]].priority, .pos = s->pos[i],
                                       .legs_done = s->legs_done[i], .legs_total = s->legs_total[i],
                                       .state = "driving", .wait_on = -1};
                tb_events_robot(s->ev, t, s->time_s, i, &e);
            }

        for (int i = 0; i < s->n; i++) {
            const float l = s->agents ? s->agents[i].half_axle_px : s->rad[i];
            tb_physics_drive(s->ph, i, w[i].vl, w[i].vr, l);
        }
        nspp_disk mv[NSPP_MAX_MOVERS];
        int nm = 0;
        if (s->agents) {
            nm = s->n_movers;
            for (int k = 0; k < nm; k++) {
                mv[k].c = s->movers[k].pos;
                mv[k].r = s->movers[k].def.radius_px;
                tb_physics_move_mover(s->ph, k, mv[k].c, dt);
            }
        } else {
            nm = tb_baseline_mover_count(&s->bst);
            for (int k = 0; k < nm; k++) {
                mv[k] = tb_baseline_mover(&s->bst, k);
                tb_physics_move_mover(s->ph, k, mv[k].c, dt);
            }
        }
        tb_physics_step(s->ph, dt);
        {
            tb_contact cts[64];
            const int nc = tb_physics_take_contacts(s->ph, cts, 64);
            tb_events_contacts(s->ev, t, s->time_s + dt, cts, nc < 64 ? nc : 64);
        }
        s->time_s += dt;
        res->steps++;

        for (int i = 0; i < s->n; i++) {
            const nspp_vec p = tb_physics_robot_pos(s->ph, i);
            res->robots[i].length_px += hypotf(p.x - s->pos[i].x, p.y - s->pos[i].y);
            s->pos[i] = p;
            s->heading[i] = tb_physics_robot_heading(s->ph, i);
            if (s->agents && s->faulty) { /* localisation: the truth, delayed and noisy */
                tb_fault_sim_sense(&s->fsim, i, p, s->heading[i], &s->est_pos[i], &s->est_heading[i]);
                nspp_agent_set_pose(&s->agents[i], s->est_pos[i], s->est_heading[i],
                                    fmaxf(0.0f, s->time_s - sc->faults.pose_latency_s));
            } else if (s->agents) { /* Box2D's pose is the truth; localisation is exact */
                s->est_pos[i] = p;
                s->est_heading[i] = s->heading[i];
                nspp_agent_set_pose(&s->agents[i], p, s->heading[i], s->time_s);
            }
            const vec_buf *tr = &s->trail[i];
            if (hypotf(p.x - tr->v[tr->n - 1].x, p.y - tr->v[tr->n - 1].y) >= TB_TRAIL_STEP_PX)
                vec_push(&s->trail[i], p);
        }
        for (int k = 0; k < nm; k++)
            mv[k].c = tb_physics_mover_pos(s->ph, k);
        clearances(sc, s->pos, s->rad, s->n, mv, nm, &res->min_clear_rr_px, &res->min_clear_ro_px);
        res->collisions = tb_physics_collisions(s->ph);

        /* Arrival: the fleet ends a leg at its next step; baselines at the next tick. */
        int all = 1;
        for (int i = 0; i < s->n; i++) {
            if (robot_arrived(s, i)) {
                if (arrival[i] < 0.0f) {
                    arrival[i] = s->time_s - dt; /* the leg ended before this tick's motion */
                    if (s->agents) /* it stopped when it declared: where it is now is where it was */
                        res->robots[i].arrive_err_px = hypotf(s->pos[i].x - s->agents[i].leg_goal.x,
                                                              s->pos[i].y - s->agents[i].leg_goal.y);
                }
            } else if (!(s->faulty && tb_fault_sim_stalled(&s->fsim, i, s->time_s))) {
                all = 0; /* a stalled robot is not waited for */
            }
        }
        if (all)
            break;
        /* Stall: nothing moved and no leg ended for TB_STALL_S. */
        int legs = 0, moved = 0;
        for (int i = 0; i < s->n; i++) {
            legs += s->agents ? s->agents[i].legs_done : s->legs_done[i];
            if (!robot_arrived(s, i) &&
                hypotf(s->pos[i].x - stall_pos[i].x, s->pos[i].y - stall_pos[i].y) > TB_STALL_PX)
                moved = 1;
        }
        if (moved || legs != stall_legs) {
            memcpy(stall_pos, s->pos, sizeof stall_pos);
            stall_legs = legs;
            stall_t0 = s->time_s;
        } else if (s->time_s - stall_t0 >= TB_STALL_S) {
            res->stalled = 1;
            break;
        }
        if (!s->agents) {
            /* The baseline's own arrival check runs at the start of the next tick: do it
             * here too so the run ends as soon as the last robot is in. */
            int done = 1;
            for (int i = 0; i < s->n; i++)
                done &= s->legs_done[i] >= s->legs_total[i] ||
                        (s->legs_done[i] == s->legs_total[i] - 1 &&
                         hypotf(s->pos[i].x - s->leg_goal[i].x, s->pos[i].y - s->leg_goal[i].y) <=
                             TB_BASELINE_ARRIVE_PX);
            if (done) {
                for (int i = 0; i < s->n; i++) {
                    if (s->legs_done[i] < s->legs_total[i]) {
                        s->legs_done[i] = s->legs_total[i];
                        arrival[i] = s->time_s;
                    }
                }
                note_legs(s);
                break;
            }
        }
    }
    res->wall_s = now_s() - wall0;
    res->time_s = s->time_s;
    res->step_mean_ms = res->steps ? 1e3 * step_sum / res->steps : 0.0;

    /* Results per robot, fleet metrics (Eq. 7-8). */
    res->n = s->n;
    float sum = 0.0f, mx = 0.0f, last = 0.0f;
    for (int i = 0; i < s->n; i++) {
        tb_robot_result *rr = &res->robots[i];
        const tb_robot_spec *rs = &sc->robots[s->order[i]];
        rr->priority = rs->priority;
        rr->round_trips = rs->round_trips;
        rr->arrival_s = arrival[i];
        if (s->agents) {
            const nspp_agent *r = &s->agents[i];
            rr->legs_done = r->legs_done;
            rr->legs_total = r->legs_total;
            rr->sector_waits = r->sector_waits;
            rr->route_waits = r->route_waits;
            rr->yields = r->yields;
            rr->sector_wait_s = r->sector_wait_s;
            rr->route_wait_s = r->route_wait_s;
            rr->guard_stops = r->guard_stops;
            rr->lost_events = r->lost_events;
            rr->stalled = s->faulty && tb_fault_sim_stalled(&s->fsim, i, s->time_s);
            res->stalled_robots += rr->stalled;
        } else {
            rr->legs_done = s->legs_done[i];
            rr->legs_total = s->legs_total[i];
        }
        tb_ev_summary es;
        tb_events_summary(s->ev, i, &es);
        rr->longest_wait_s = es.longest_wait_s;
        snprintf(rr->longest_wait_cause, sizeof rr->longest_wait_cause, "%s", tb_wait_cause_name(es.longest_cause));
        rr->longest_wait_on = es.longest_on >= 0 ? sc->robots[s->order[es.longest_on]].priority : -1;
        snprintf(rr->doing, sizeof rr->doing, "%s", es.doing);
        rr->doing_s = es.doing_s;
        rr->end_pos = s->pos[i];
        if (arrival[i] >= 0.0f) {
            res->arrived++;
            if (arrival[i] > last)
                last = arrival[i];
        }
        sum += rr->length_px;
        if (rr->length_px > mx)
            mx = rr->length_px;
    }
    res->atl_px = s->n ? sum / (float)s->n : 0.0f;
    res->mtl_px = mx;
    res->makespan_s = res->arrived == s->n ? last : s->time_s;
    if (s->pt.n > 0) {
        qsort(s->pt.t, (size_t)s->pt.n, sizeof(double), cmp_double);
        double acc = 0.0;
        for (long k = 0; k < s->pt.n; k++)
            acc += s->pt.t[k];
        res->n_plans = s->pt.n;
        res->plan_mean_ms = 1e3 * acc / (double)s->pt.n;
        long k99 = (long)ceil(0.99 * (double)s->pt.n) - 1;
        if (k99 < 0)
            k99 = 0;
        res->plan_p99_ms = 1e3 * s->pt.t[k99];
        res->plan_max_ms = 1e3 * s->pt.t[s->pt.n - 1];
    }
    const int coll = res->collisions.robot_robot + res->collisions.robot_obstacle;
    int excused = 0; /* stalled robots that did not arrive */
    for (int i = 0; i < s->n; i++)
        excused += res->robots[i].stalled && arrival[i] < 0.0f;
    res->ok = res->arrived + excused == s->n && coll == 0 && res->error[0] == '\0';

    if (s->rd) {
        char file[1100];
        snprintf(file, sizeof file, "%s/frame_%06d.png", s->o.frames_dir ? s->o.frames_dir : ".", res->steps);
        draw_frame(s, 0, file);
        snprintf(file, sizeof file, "%s/final.png", s->o.frames_dir ? s->o.frames_dir : ".");
        if (s->o.frames_dir)
            draw_frame(s, 1, file);
    }
    res->anim_frames = tb_anim_frames(s->anim);
    res->events = tb_events_count(s->ev);
    {
        char err[256];
        const int ev_rc = tb_events_close(s->ev), an_rc = tb_anim_close(s->anim, err, sizeof err);
        s->ev = NULL;
        s->anim = NULL;
        if (ev_rc || an_rc) {
            snprintf(res->error, sizeof res->error, "%s: %s", ev_rc ? s->o.events_path : s->o.anim_path,
                     ev_rc ? "cannot write the event log" : err);
            rc = 3;
            goto out;
        }
    }
    rc = res->ok ? 0 : 1;
    if (res->error[0])
        fprintf(stderr, "%s\n", res->error);
out:
    if (rc >= 2)
        fprintf(stderr, "%s\n", res->error);
    free_state(s);
    free(s);
    return rc;
}

/* ---------------------------------------------------------------- output */

/* A clearance, or "-" when there was nothing to measure (one robot: no pair). */
static const char *fmt_px(char *buf, size_t n, float v)
{
    if (!isfinite(v))
        snprintf(buf, n, "-");
    else
        snprintf(buf, n, "%.1f px", v);
    return buf;
}

static void json_num(FILE *f, float v)
{
    if (isfinite(v))
        fprintf(f, "%.3f", v);
    else
        fputs("null", f);
}

static const char *fmt_time(char *buf, size_t n, float t)
{
    if (t < 0.0f)
        snprintf(buf, n, "-");
    else
        snprintf(buf, n, "%.2f", t);
    return buf;
}

void tb_result_print(FILE *out, const tb_scenario *sc, const tb_result *r)
{
    fprintf(out, "%s: %d robots, %d obstacles, %d moving, %s world %d x %d px, tick %.3f s\n", r->name, r->n,
            sc->n_obstacles, sc->n_movers, sc->circle ? "circular" : "rectangular", sc->width_px, sc->height_px,
            sc->tick_s);
    fprintf(out, "method: %s\n", tb_method_label(r->method));
    fprintf(out, "faults: %s%s\n\n", r->faults,
            strcmp(r->faults, "none") && r->method != TB_METHOD_NSPP ? " (not applied: nspp only)" : "");
    fprintf(out, "robot  length_px  arrival_s  trips  legs   sector_waits  route_waits  yields\n");
    for (int i = 0; i < r->n; i++) {
        const tb_robot_result *b = &r->robots[i];
        char at[32], trips[32];
        if (b->round_trips > 0)
            snprintf(trips, sizeof trips, "%d/%d", b->legs_done / 2, b->round_trips);
        else
            snprintf(trips, sizeof trips, "-");
        /* Waits and yields are the fleet's: a baseline has none to count ("-"). */
        char sw[16] = "-", rw[16] = "-", yl[16] = "-";
        if (r->method == TB_METHOD_NSPP) {
            snprintf(sw, sizeof sw, "%d", b->sector_waits);
            snprintf(rw, sizeof rw, "%d", b->route_waits);
            snprintf(yl, sizeof yl, "%d", b->yields);
        }
        fprintf(out, "%5d  %9.1f  %9s  %5s  %2d/%-2d  %12s  %11s  %6s\n", b->priority, b->length_px,
                fmt_time(at, sizeof at, b->arrival_s), trips, b->legs_done, b->legs_total, sw, rw, yl);
    }
    fprintf(out, "\nfleet: ATL %.1f px  MTL %.1f px  makespan %.2f s  arrived %d/%d\n", r->atl_px, r->mtl_px,
            r->makespan_s, r->arrived, r->n);
    fprintf(out, "collisions: robot-robot %d  robot-obstacle %d (boundary %d, moving %d)\n", r->collisions.robot_robot,
            r->collisions.robot_obstacle, r->collisions.robot_wall, r->collisions.robot_mover);
    char rr_s[32], ro_s[32];
    fprintf(out, "min clearance: robot-robot %s  robot-obstacle %s\n", fmt_px(rr_s, sizeof rr_s, r->min_clear_rr_px),
            fmt_px(ro_s, sizeof ro_s, r->min_clear_ro_px));
    if (r->method == TB_METHOD_NSPP) {
        float worst = -1.0f;
        int guards = 0, lost = 0;
        for (int i = 0; i < r->n; i++) {
            worst = fmaxf(worst, r->robots[i].arrive_err_px);
            guards += r->robots[i].guard_stops;
            lost += r->robots[i].lost_events;
        }
        fprintf(out, "robustness: guard stops");
        for (int i = 0; i < r->n; i++)
            fprintf(out, " %d", r->robots[i].guard_stops);
        fprintf(out, " (total %d); lost peers %d; declared-vs-true arrival at most ", guards, lost);
        if (worst >= 0.0f)
            fprintf(out, "%.1f px", worst);
        else
            fprintf(out, "-");
        if (r->stalled_robots)
            fprintf(out, "; stalled robots %d", r->stalled_robots);
        fputc('\n', out);
    }
    int waited = 0;
    for (int i = 0; i < r->n; i++)
        waited |= r->robots[i].longest_wait_s > 0.0f;
    if (waited) {
        fprintf(out, "longest wait:");
        for (int i = 0; i < r->n; i++) {
            const tb_robot_result *b = &r->robots[i];
            if (b->longest_wait_s <= 0.0f)
                fprintf(out, "%s %d -", i ? "," : "", b->priority);
            else if (b->longest_wait_on > 0)
                fprintf(out, "%s %d %.2f s %s (robot %d)", i ? "," : "", b->priority, b->longest_wait_s,
                        b->longest_wait_cause, b->longest_wait_on);
            else
                fprintf(out, "%s %d %.2f s %s", i ? "," : "", b->priority, b->longest_wait_s, b->longest_wait_cause);
        }
        fputc('\n', out);
    }
    if (r->n_plans > 0)
        fprintf(out, "planner: %ld plans, %.3f ms mean, %.3f ms p99, %.3f ms max per plan; fleet step %.3f ms mean\n",
                r->n_plans, r->plan_mean_ms, r->plan_p99_ms, r->plan_max_ms, r->step_mean_ms);
    else
        fprintf(out, "controller: %.3f ms mean per tick\n", r->step_mean_ms);
    if (r->capacity_warnings)
        fprintf(out, "warning: %d fleet steps hit a planner capacity (NSPP_ERR_CAPACITY%s%s)\n", r->capacity_warnings,
                r->capacity_detail[0] ? ": " : "", r->capacity_detail);
    fprintf(out, "run: %d of %d ticks, %.2f s simulated, %.2f s wall, %d frames%s\n", r->steps, r->steps_max,
            r->time_s, r->wall_s, r->frames, r->stalled ? "; stopped early: nothing moved for 60 s" : "");
    const int coll = r->collisions.robot_robot + r->collisions.robot_obstacle;
    if (r->ok) {
        fprintf(out, "result: OK: every robot arrived (all trips)%s, no collision\n",
                r->stalled_robots ? " but the stalled ones" : "");
        return;
    }
    fprintf(out, "result: FAILED: %d/%d robots arrived, %d collisions%s%s\n", r->arrived, r->n, coll,
            r->error[0] ? "; " : "", r->error);
    /* What each robot that did not arrive was doing last, and for how long. */
    for (int i = 0; i < r->n; i++) {
        const tb_robot_result *b = &r->robots[i];
        if (b->arrival_s >= 0.0f)
            continue;
        fprintf(out, "robot %d did not arrive (leg %d of %d): %s for the last %.2f s, at [%.0f, %.0f]\n", b->priority,
                b->legs_done + 1, b->legs_total, b->doing[0] ? b->doing : "driving", b->doing_s, b->end_pos.x,
                b->end_pos.y);
    }
}

/* A JSON string literal (quotes, backslashes and control characters escaped). */
static void json_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        const unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            fprintf(f, "\\%c", c);
        else if (c < 0x20)
            fprintf(f, "\\u%04x", c);
        else
            fputc(c, f);
    }
    fputc('"', f);
}

int tb_result_write_json(const char *path, const tb_scenario *sc, const tb_result *r)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    fprintf(f, "{\n  \"scenario\": ");
    json_str(f, r->name);
    fprintf(f, ",\n  \"file\": ");
    json_str(f, sc->file);
    fprintf(f, ",\n  \"method\": \"%s\",\n", tb_method_name(r->method));
    fprintf(f, "  \"ok\": %s,\n  \"faults\": ", r->ok ? "true" : "false");
    json_str(f, r->faults);
    fprintf(f, ",\n  \"robots\": [\n");
    for (int i = 0; i < r->n; i++) {
        const tb_robot_result *b = &r->robots[i];
        char at[32];
        if (b->arrival_s < 0.0f)
            snprintf(at, sizeof at, "null");
        else
            snprintf(at, sizeof at, "%.3f", b->arrival_s);
        fprintf(f,
                "    {\"priority\": %d, \"length_px\": %.3f, \"arrival_s\": %s, \"legs_done\": %d, "
                "\"legs_total\": %d, \"round_trips\": %d, ",
                b->priority, b->length_px, at, b->legs_done, b->legs_total, b->round_trips);
        if (r->method == TB_METHOD_NSPP)
            fprintf(f, "\"sector_waits\": %d, \"route_waits\": %d, \"yields\": %d, \"sector_wait_s\": %.3f, "
                       "\"route_wait_s\": %.3f, \"leg_len_px\": [",
                    b->sector_waits, b->route_waits, b->yields, b->sector_wait_s, b->route_wait_s);
        else /* a baseline has no fleet waits or yields */
            fprintf(f, "\"sector_waits\": null, \"route_waits\": null, \"yields\": null, \"sector_wait_s\": null, "
                       "\"route_wait_s\": null, \"leg_len_px\": [");
        for (int k = 0; k < b->n_legs; k++)
            fprintf(f, "%s%.3f", k ? ", " : "", b->leg_len_px[k]);
        if (r->method == TB_METHOD_NSPP)
            fprintf(f, "], \"longest_wait_s\": %.3f, \"longest_wait_cause\": ", b->longest_wait_s);
        else
            fputs("], \"longest_wait_s\": null, \"longest_wait_cause\": ", f);
        if (b->longest_wait_s > 0.0f)
            json_str(f, b->longest_wait_cause);
        else
            fputs("null", f);
        if (b->longest_wait_on > 0)
            fprintf(f, ", \"longest_wait_on\": %d", b->longest_wait_on);
        else
            fputs(", \"longest_wait_on\": null", f);
        if (r->method == TB_METHOD_NSPP) {
            fprintf(f, ", \"guard_stops\": %d, \"lost_peers\": %d, \"stalled\": %s, \"arrive_error_px\": ",
                    b->guard_stops, b->lost_events, b->stalled ? "true" : "false");
            if (b->arrive_err_px >= 0.0f)
                fprintf(f, "%.3f", b->arrive_err_px);
            else
                fputs("null", f);
        }
        fputs(", \"last_doing\": ", f);
        if (b->arrival_s < 0.0f) {
            json_str(f, b->doing[0] ? b->doing : "driving");
            fprintf(f, ", \"last_doing_s\": %.3f", b->doing_s);
        } else {
            fputs("null, \"last_doing_s\": null", f);
        }
        fprintf(f, "}%s\n", i + 1 < r->n ? "," : "");
    }
    fprintf(f, "  ],\n  \"arrived\": %d,\n  \"atl_px\": %.3f,\n  \"mtl_px\": %.3f,\n  \"makespan_s\": %.3f,\n",
            r->arrived, r->atl_px, r->mtl_px, r->makespan_s);
    fprintf(f, "  \"collisions\": {\"robot_robot\": %d, \"robot_obstacle\": %d, \"robot_boundary\": %d, "
               "\"robot_moving\": %d},\n",
            r->collisions.robot_robot, r->collisions.robot_obstacle, r->collisions.robot_wall,
            r->collisions.robot_mover);
    fprintf(f, "  \"min_clearance_px\": {\"robot_robot\": ");
    json_num(f, r->min_clear_rr_px);
    fprintf(f, ", \"robot_obstacle\": ");
    json_num(f, r->min_clear_ro_px);
    fprintf(f, "},\n");
    if (r->n_plans > 0)
        fprintf(f, "  \"planner\": {\"plans\": %ld, \"mean_ms\": %.4f, \"p99_ms\": %.4f, \"max_ms\": %.4f, "
                   "\"fleet_step_mean_ms\": %.4f},\n",
                r->n_plans, r->plan_mean_ms, r->plan_p99_ms, r->plan_max_ms, r->step_mean_ms);
    else /* nothing planned (a baseline): no plan times to give */
        fprintf(f, "  \"planner\": {\"plans\": 0, \"mean_ms\": null, \"p99_ms\": null, \"max_ms\": null, "
                   "\"fleet_step_mean_ms\": %.4f},\n",
                r->step_mean_ms);
    fprintf(f, "  \"stalled\": %s,\n  \"events\": %ld,\n  \"anim_frames\": %d,\n", r->stalled ? "true" : "false",
            r->events, r->anim_frames);
    fprintf(f, "  \"steps\": %d,\n  \"steps_max\": %d,\n  \"time_s\": %.3f,\n  \"wall_s\": %.3f,\n  \"frames\": %d\n}\n",
            r->steps, r->steps_max, r->time_s, r->wall_s, r->frames);
    return fclose(f) == 0 ? 0 : -1;
}
