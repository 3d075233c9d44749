/* The baseline driver of the run loop (run_int.h): SDA, ROA, ORCA or WHCA through
 * tb_baseline_step, with the legs and round trips kept here. */
#include "run_int.h"

#include <math.h>

/* A leg ends this close to its goal (the fleet's default arrive tolerance). */
#define TB_BASELINE_ARRIVE_PX 2.0f

static int setup_baseline(tb_run_state *s)
{
    const tb_scenario *sc = s->sc;
    tb_run_sort_by_priority(s);
    for (int i = 0; i < s->n; i++) {
        const tb_robot_spec *r = &sc->robots[s->order[i]];
        s->pos[i] = r->start;
        s->heading[i] = r->heading_deg * TB_PI_F / 180.0f;
        s->half_axle_px[i] = r->radius_px;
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
        tb_run_set_error(s->res, "%s: %s", sc->file, err);
        return 2;
    }
    for (int k = 0; k < sc->n_movers; k++)
        s->mdefs[k] = (nspp_mover_def){sc->movers[k].radius_px, sc->movers[k].path, sc->movers[k].n,
                                       sc->movers[k].speed_px_s};
    if (tb_baseline_set_movers(&s->bst, s->mdefs, sc->n_movers) != 0) {
        tb_run_set_error(s->res, "%s: %s", sc->file, "more moving obstacles than NSPP_MAX_MOVERS");
        return 2;
    }
    return 0;
}

static int tick_baseline(tb_run_state *s, float dt, nspp_wheels *w)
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

static int baseline_legs(const tb_run_state *s, int i, int *total)
{
    *total = s->legs_total[i];
    return s->legs_done[i];
}

static int baseline_movers(const tb_run_state *s, nspp_disk *out)
{
    const int nm = tb_baseline_mover_count(&s->bst);
    for (int k = 0; k < nm; k++)
        out[k] = tb_baseline_mover(&s->bst, k);
    return nm;
}

static void baseline_events(tb_run_state *s, int t)
{
    const tb_scenario *sc = s->sc;
    for (int i = 0; i < s->n; i++) {
        const tb_ev_robot e = {.priority = sc->robots[s->order[i]].priority, .pos = s->pos[i],
                               .legs_done = s->legs_done[i], .legs_total = s->legs_total[i],
                               .state = "driving", .wait_on = -1};
        tb_events_robot(s->ev, t, s->time_s, i, &e);
    }
}

/* The baseline's own arrival check runs at the start of the next tick: do it here too
 * so the run ends as soon as the last robot is in. */
static int baseline_all_in(tb_run_state *s, float *arrival)
{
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
        return 1;
    }
    return 0;
}

static void baseline_frame_robot(const tb_run_state *s, int i, tb_frame_robot *b)
{
    b->goal = s->leg_goal[i];
}

static void baseline_result(tb_run_state *s, int i, tb_robot_result *rr)
{
    rr->legs_done = s->legs_done[i];
    rr->legs_total = s->legs_total[i];
}

static void baseline_free(tb_run_state *s)
{
    tb_baseline_free(&s->bst);
}

const tb_run_driver tb_run_baseline = {
    .setup = setup_baseline, .tick = tick_baseline, .free = baseline_free,
    .legs = baseline_legs, .movers = baseline_movers, .events = baseline_events,
    .all_in = baseline_all_in,
    .frame_robot = baseline_frame_robot, .result = baseline_result,
};
