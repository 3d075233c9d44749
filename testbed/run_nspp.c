/* The NSPP driver of the run loop (run_int.h): one agent per robot, every agent on its
 * own view of the others through a simulated bus (faulty when the scenario injects
 * faults), scripted movers observed by all. */
#include "run_int.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <nspp/geom.h>

/* Planner phase hook: a plan spans its first phase to NSPP_PHASE_DONE. A plan that
 * reports only DONE (nothing to build) is timed from the end of the previous plan or
 * the start of the fleet step, an upper bound. */
static void plan_hook(void *ctx, nspp_planner_phase phase)
{
    tb_plan_timer *pt = ctx;
    const double t = tb_run_now_s();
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

static int setup_nspp(tb_run_state *s)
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
        tb_run_set_error(s->res, "%s: rejected: %s", sc->file, what);
        return 2;
    }
    tb_run_sort_by_priority(s);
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
            tb_run_set_error(s->res, "%s: rejected by nspp_mover_init: %s", sc->file, nspp_status_str(ms));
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
    if (sc->nspp.set.site_offset)
        def.planner.site_offset_px = sc->nspp.site_offset_px;
    if (sc->nspp.set.priority_mode)
        def.avoid.priority_mode = (nspp_priority_mode)sc->nspp.priority_mode;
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
        /* Half the steering gain when the heading bound is wider than 0.05 rad (F2: 0.09),
         * which halves the heading noise passed to the wheels; steering, the look-ahead and
         * following are the library's, which adapts them to the stated bounds
         * (docs/faults.md#steer). */
        def.control.tick_gain = def.heading_error_rad > 0.05f ? 0.5f : 1.0f;
        def.steer_near_movers = true;
    }
    /* The file's steering, when given, over the library's and the fault set's. */
    if (sc->nspp.set.steer)
        def.control.alpha_drive_rad = sc->nspp.steer_rad;
    if (sc->nspp.set.steer_gain)
        def.control.tick_gain = sc->nspp.steer_gain;
    if (sc->nspp.set.park_aside)
        def.park_aside = sc->nspp.park_aside != 0;
    if (sc->nspp.set.narrow_gaps)
        def.planner.narrow_gaps = sc->nspp.narrow_gaps != 0;
    if (sc->nspp.set.peer_lookahead)
        def.peer_lookahead_s = sc->nspp.peer_lookahead_s;
    if (sc->nspp.set.follow)
        def.follow_deg = sc->nspp.follow_deg;
    def.planner.phase_hook = plan_hook;
    def.planner.hook_ctx = &s->pt;
    s->adef = def;

    s->agents = calloc((size_t)(s->n > 0 ? s->n : 1), sizeof *s->agents);
#if NSPP_PLANNER_FLOOR
    s->floors = calloc((size_t)(s->n > 0 ? s->n : 1), sizeof *s->floors);
    if (!s->floors) {
        free(s->agents);
        s->agents = NULL;
    }
#endif
    if (!s->agents) {
        tb_run_set_error(s->res, "%s: out of memory%s", sc->file, "");
        return 3;
    }
    for (int i = 0; i < s->n; i++) {
        nspp_agent_def ad = def;
        ad.robot = s->rdefs[i];
        /* One static roadmap and static layer per radius for the whole fleet, built by its
         * first agent and read by the others (docs/scale.md#shared-roadmap,
         * #shared-static-layer). */
        int src = -1;
        for (int j = 0; j < i && ad.planner.window_px > 0.0f && src < 0; j++)
            if (s->agents[j].planner.rm.n_nodes > 0 && s->rdefs[j].radius_px == ad.robot.radius_px)
                src = j;
        if (src >= 0 && ad.planner.roadmap == NULL)
            ad.planner.roadmap = &s->agents[src].planner.rm;
#if NSPP_PLANNER_FLOOR
        if (src >= 0 && s->floors[src].words != NULL)
            ad.planner.floor = &s->floors[src];
#endif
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
            tb_run_set_error(s->res, "%s: rejected by nspp_agent_init: %s", sc->file, what);
            return 2;
        }
#if NSPP_PLANNER_FLOOR
        if (src < 0 && ad.planner.window_px > 0.0f)
            (void)nspp_planner_floor_view(&s->agents[i].planner, &s->floors[i]); /* none: stays zero */
#endif
        s->pos[i] = s->agents[i].pos;
        s->heading[i] = s->agents[i].heading_rad;
        s->half_axle_px[i] = s->agents[i].half_axle_px;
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
            tb_run_set_error(s->res, "%s: out of memory%s", sc->file, " (faults)");
            return 3;
        }
    }
    if (tb_bus_exchange(&s->bus, s->agents, s->n, 0.0f) != 0) {
        tb_run_set_error(s->res, "%s: rejected: a robot's message does not fit the wire format%s", sc->file, "");
        return 2;
    }
    return 0;
}

/* One tick of every robot's agent: the movers walk and are observed, everyone hears
 * everyone's present pose, every agent steps on what it heard, the new states go out and
 * each agent applies the waiting-chain rule with them (as nspp_fleet_step). */
static nspp_status tick_nspp(tb_run_state *s, float dt, nspp_wheels *w)
{
    nspp_status worst = NSPP_OK;
    for (int k = 0; k < s->n_movers; k++) {
        nspp_mover_advance(&s->movers[k], dt);
        s->observed[k] = nspp_mover_observe(&s->movers[k]);
    }
    if (tb_bus_deliver(&s->bus, s->agents, s->n, s->time_s) != 0)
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
        if (s->faulty) /* the estimate it stepped on (docs/faults.md#estimate-bound) */
            s->res->est_err_px = fmaxf(s->res->est_err_px, hypotf(s->agents[i].step_pos.x - s->pos[i].x,
                                                                  s->agents[i].step_pos.y - s->pos[i].y));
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

static int nspp_tick(tb_run_state *s, float dt, nspp_wheels *w)
{
    s->pt.floor_s = tb_run_now_s();
    s->pt.in_plan = 0;
    const nspp_status st = tick_nspp(s, dt, w);
    if (st == NSPP_ERR_CAPACITY) {
        s->res->capacity_warnings++;
    } else if (st != NSPP_OK) {
        snprintf(s->res->error, sizeof s->res->error, "%s: nspp_agent_step: %s", s->sc->file, nspp_status_str(st));
        return -1;
    }
    return 0;
}

static int nspp_legs(const tb_run_state *s, int i, int *total)
{
    *total = s->agents[i].legs_total;
    /* A robot that left its goal to let a peer by is not in until it is back
     * (docs/agent.md#parked-robots). */
    const int done = s->agents[i].legs_done;
    return done >= *total && !nspp_agent_done(&s->agents[i]) ? done - 1 : done;
}

static int nspp_movers(const tb_run_state *s, nspp_disk *out)
{
    for (int k = 0; k < s->n_movers; k++) {
        out[k].c = s->movers[k].pos;
        out[k].r = s->movers[k].def.radius_px;
    }
    return s->n_movers;
}

static void nspp_events(tb_run_state *s, int t)
{
    tb_events_agents(s->ev, t, s->time_s, s->agents, s->n);
}

static void nspp_sense(tb_run_state *s, int i)
{
    const nspp_vec p = s->pos[i];
    const tb_scenario *sc = s->sc;
    if (s->faulty) { /* localisation: the truth, delayed and noisy */
        tb_fault_sim_sense(&s->fsim, i, p, s->heading[i], &s->est_pos[i], &s->est_heading[i]);
        nspp_agent_set_pose(&s->agents[i], s->est_pos[i], s->est_heading[i],
                            fmaxf(0.0f, s->time_s - sc->faults.pose_latency_s));
    } else { /* Box2D's pose is the truth; localisation is exact */
        s->est_pos[i] = p;
        s->est_heading[i] = s->heading[i];
        nspp_agent_set_pose(&s->agents[i], p, s->heading[i], s->time_s);
    }
}

static void nspp_arrived(tb_run_state *s, int i)
{
    /* It stopped when it declared: where it is now is where it was. */
    s->res->robots[i].arrive_err_px = hypotf(s->pos[i].x - s->agents[i].leg_goal.x,
                                             s->pos[i].y - s->agents[i].leg_goal.y);
}

static void nspp_frame_robot(const tb_run_state *s, int i, tb_frame_robot *b)
{
    const tb_robot_spec *rs = &s->sc->robots[s->order[i]];
    const nspp_agent *r = &s->agents[i];
    b->goal = r->leg_goal;
    b->path = r->path.p;
    b->path_n = r->path.n;
    b->waiting = r->state == NSPP_ROBOT_WAIT_SECTOR || r->state == NSPP_ROBOT_WAIT_ROUTE;
    b->sector_r_px = r->def.avoid.sector_h * rs->radius_px;
    b->sector_half_rad = r->def.avoid.sector_deg * TB_PI_F / 180.0f;
}

/* Frames draw the GVD of one robot (--view): its own planner, with the same tunables. */
static void nspp_init_view(tb_run_state *s)
{
    const tb_scenario *sc = s->sc;
    if (s->o.view >= 0) {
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

/* What the view robot heard and saw, planned again for display. */
static void nspp_draw_view(tb_run_state *s, tb_frame *f, nspp_disk *vdisks)
{
    if (!s->view_planner)
        return;
    const tb_scenario *sc = s->sc;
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
    f->view_number = sc->robots[s->order[vi]].priority;
    f->gvd_edges = s->gvd_edges;
    f->n_gvd_edges = ne;
    f->nav = s->nav;
    f->n_nav = nn;
    f->view_disks = vdisks;
    f->n_view_disks = nd;
    f->view_dilate_px = s->rad[vi] + sc->nspp.margin_px;
}

static void nspp_result(tb_run_state *s, int i, tb_robot_result *rr)
{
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
    tb_tis_from_agent(rr->tis_s, r);
    rr->stalled = s->faulty && tb_fault_sim_stalled(&s->fsim, i, s->time_s);
    s->res->stalled_robots += rr->stalled;
}

static void nspp_free(tb_run_state *s)
{
    free(s->agents);
#if NSPP_PLANNER_FLOOR
    free(s->floors);
#endif
    tb_bus_free(&s->bus);
    tb_fault_sim_free(&s->fsim);
    free(s->view_planner);
    free(s->gvd_edges);
    free(s->nav);
}

const tb_run_driver tb_run_nspp = {
    .setup = setup_nspp, .tick = nspp_tick, .free = nspp_free,
    .legs = nspp_legs, .movers = nspp_movers, .events = nspp_events,
    .sense = nspp_sense, .arrived = nspp_arrived,
    .frame_robot = nspp_frame_robot, .result = nspp_result,
    .view_init = nspp_init_view, .view = nspp_draw_view,
};
