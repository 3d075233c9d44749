/* The single-run loop (tb_run): scenario -> the method's driver (run_int.h: the NSPP
 * fleet in run_nspp.c, a baseline in run_baseline.c) + Box2D, metrics, frames. */
#include "run_int.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include <nspp/geom.h>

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

double tb_run_now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* ---------------------------------------------------------------- growable arrays */

static int vec_push(tb_vec_buf *b, nspp_vec p)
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

static int robot_arrived(const tb_run_state *s, int i)
{
    int total;
    return s->drv->legs(s, i, &total) >= total;
}

static int legs_of(const tb_run_state *s, int i)
{
    int total;
    return s->drv->legs(s, i, &total);
}

/* Record the length of every leg that ended since the last call. */
static void note_legs(tb_run_state *s)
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

void tb_run_set_error(tb_result *res, const char *fmt, const char *a, const char *b)
{
    snprintf(res->error, sizeof res->error, fmt, a, b);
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

static void draw_frame(tb_run_state *s, int final_picture, const char *file)
{
    const tb_scenario *sc = s->sc;
    tb_frame_robot fr[NSPP_MAX_ROBOTS];
    nspp_disk movers[NSPP_MAX_MOVERS];
    nspp_disk vdisks[NSPP_MAX_DISKS];
    memset(fr, 0, sizeof fr);
    const int nm = s->drv->movers(s, movers);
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
        s->drv->frame_robot(s, i, b);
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
    if (!final_picture && s->drv->view && s->view_index >= 0)
        s->drv->view(s, &f, vdisks);
    tb_render_frame(s->rd, &f);
    if (s->o.frames_dir && tb_render_write_png(s->rd, file) == 0)
        s->res->frames++;
    if (s->anim && !final_picture)
        tb_anim_add(s->anim, tb_render_pixels(s->rd, NULL, NULL));
}

/* s->order: the scenario's robots by ascending priority number, as the fleet orders
 * them (insertion sort: n <= NSPP_MAX_ROBOTS); sets s->n. */
void tb_run_sort_by_priority(tb_run_state *s)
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

static void free_state(tb_run_state *s)
{
    for (int i = 0; i < NSPP_MAX_ROBOTS; i++)
        free(s->trail[i].v);
    free(s->pt.t);
    if (s->drv)
        s->drv->free(s);
    tb_render_free(s->rd);
    tb_physics_free(s->ph);
    tb_events_close(s->ev);
    char err[256];
    tb_anim_close(s->anim, err, sizeof err);
}

/* The Box2D world with every body, the event log, and with frames on the renderer, the
 * animation and the view robot. Returns 0, or 3 with s->res->error set. */
static int start_run(tb_run_state *s)
{
    const tb_scenario *sc = s->sc;
    tb_result *res = s->res;
    const float dt = sc->tick_s;
    s->ph = tb_physics_new((float)sc->width_px, (float)sc->height_px, sc->circle);
    if (!s->ph) {
        snprintf(res->error, sizeof res->error, "%s: out of memory (physics)", sc->file);
        return 3;
    }
    for (int k = 0; k < sc->n_obstacles; k++)
        if (tb_physics_add_obstacle(s->ph, sc->obstacles[k].v, sc->obstacles[k].n) < 0 && !s->o.quiet)
            fprintf(stderr, "%s: warning: $.obstacles[%d] could not be decomposed; using its edges\n", sc->file, k);
    for (int i = 0; i < s->n; i++) {
        s->rad[i] = sc->robots[s->order[i]].radius_px;
        tb_physics_add_robot(s->ph, s->pos[i], s->heading[i], s->rad[i]);
        vec_push(&s->trail[i], s->pos[i]);
    }
    {
        nspp_disk mv[NSPP_MAX_MOVERS];
        const int nm = s->drv->movers(s, mv);
        for (int k = 0; k < nm; k++)
            tb_physics_add_mover(s->ph, mv[k].c, mv[k].r);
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
            return 3;
        }
    }
    /* Frames: the directory, a renderer and the view robot's own planner. */
    if (s->o.frames_dir || s->o.anim_path) {
        if (s->o.frames_dir && mkdir_p(s->o.frames_dir) != 0) {
            snprintf(res->error, sizeof res->error, "%s: cannot create the directory: %s", s->o.frames_dir,
                     strerror(errno));
            return 3;
        }
        char err[256];
        const float dil = (s->n > 0 ? s->rad[0] : 20.0f) + sc->nspp.margin_px;
        s->rd = tb_render_new(sc, dil, err, sizeof err);
        if (!s->rd) {
            snprintf(res->error, sizeof res->error, "%s: %s", s->o.frames_dir ? s->o.frames_dir : s->o.anim_path, err);
            return 3;
        }
        if (s->o.anim_path) {
            int w, h;
            tb_render_pixels(s->rd, &w, &h);
            s->anim = tb_anim_new(s->o.anim_path, w, h, (float)s->o.every * dt, err, sizeof err);
            if (!s->anim) {
                snprintf(res->error, sizeof res->error, "%s", err);
                return 3;
            }
        }
        if (s->drv->view_init)
            s->drv->view_init(s);
    }
    return 0;
}

/* Results per robot, fleet metrics (Eq. 7-8), plan times and the verdict. */
static void fill_results(tb_run_state *s, const float *arrival)
{
    const tb_scenario *sc = s->sc;
    tb_result *res = s->res;
    res->n = s->n;
    float sum = 0.0f, mx = 0.0f, last = 0.0f;
    for (int i = 0; i < s->n; i++) {
        tb_robot_result *rr = &res->robots[i];
        const tb_robot_spec *rs = &sc->robots[s->order[i]];
        rr->priority = rs->priority;
        rr->round_trips = rs->round_trips;
        rr->arrival_s = arrival[i];
        s->drv->result(s, i, rr);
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
}

int tb_run(const tb_scenario *sc, const tb_run_opts *opts, tb_result *res)
{
    tb_run_state *s = calloc(1, sizeof *s);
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
    for (int i = 0; i < NSPP_MAX_ROBOTS; i++) {
        res->robots[i].arrive_err_px = -1.0f;
        tb_tis_baseline_init(res->robots[i].tis_s);
    }
    tb_faults_describe(&sc->faults, res->faults, sizeof res->faults);
    const int steps = s->o.steps > 0 ? s->o.steps : sc->steps;
    res->steps_max = steps;
    const float dt = sc->tick_s;
    int rc = 0;

    s->drv = s->method == TB_METHOD_NSPP ? &tb_run_nspp : &tb_run_baseline;
    rc = s->drv->setup(s);
    if (rc) {
        fprintf(stderr, "%s\n", res->error);
        free_state(s);
        free(s);
        return rc;
    }
    rc = start_run(s);
    if (rc)
        goto out;

    const double wall0 = tb_run_now_s();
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
        const double t0 = tb_run_now_s();
        if (s->drv->tick(s, dt, w) != 0)
            break;
        step_sum += tb_run_now_s() - t0;
        note_legs(s);
        s->drv->events(s, t);

        if (s->drv == &tb_run_baseline)
            for (int i = 0; i < s->n; i++)
                if (s->legs_done[i] < s->legs_total[i])
                    tb_tis_baseline_tick(res->robots[i].tis_s, w[i].vl, w[i].vr, dt);
        for (int i = 0; i < s->n; i++)
            tb_physics_drive(s->ph, i, w[i].vl, w[i].vr, s->half_axle_px[i]);
        nspp_disk mv[NSPP_MAX_MOVERS];
        const int nm = s->drv->movers(s, mv);
        for (int k = 0; k < nm; k++)
            tb_physics_move_mover(s->ph, k, mv[k].c, dt);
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
            if (s->drv->sense)
                s->drv->sense(s, i);
            const tb_vec_buf *tr = &s->trail[i];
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
                    if (s->drv->arrived)
                        s->drv->arrived(s, i);
                }
            } else {
                arrival[i] = -1.0f; /* not in (any more: a parked robot stepped aside) */
                if (!(s->faulty && tb_fault_sim_stalled(&s->fsim, i, s->time_s)))
                    all = 0; /* a stalled robot is not waited for */
            }
        }
        if (all)
            break;
        /* Stall: nothing moved and no leg ended for TB_STALL_S. */
        int legs = 0, moved = 0;
        for (int i = 0; i < s->n; i++) {
            legs += legs_of(s, i);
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
        if (s->drv->all_in && s->drv->all_in(s, arrival)) {
            note_legs(s);
            break;
        }
    }
    res->wall_s = tb_run_now_s() - wall0;
    res->time_s = s->time_s;
    res->step_mean_ms = res->steps ? 1e3 * step_sum / res->steps : 0.0;

    fill_results(s, arrival);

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
