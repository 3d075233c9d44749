/* Event log: per-robot state diffed between ticks (see events.h, docs/events.md). */
#include "events.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <nspp/avoid.h>
#include <nspp/graph.h>
#include <nspp/voronoi.h>

typedef struct ev_robot_track {
    int seen;             /* a previous tick exists */
    tb_ev_robot prev;
    float wait_t0;        /* current wait: when it began */
    float yield_t0;
    float longest_s;
    tb_wait_cause longest_cause;
    int longest_on;
    char doing[96];       /* current activity and when it began */
    float doing_t0;
    float last_t;         /* time of the last observation */
    float last_dt;        /* and the tick length before it */
} ev_robot_track;

struct tb_events {
    FILE *f;
    int io_error;
    long count;
    int n;
    int priority[NSPP_MAX_ROBOTS];
    ev_robot_track r[NSPP_MAX_ROBOTS];
};

const char *tb_wait_cause_name(tb_wait_cause c)
{
    switch (c) {
    case TB_WAIT_SECTOR: return "sector";
    case TB_WAIT_CORRIDOR: return "corridor";
    case TB_WAIT_NO_ROUTE: return "no_route";
    case TB_WAIT_GUARD: return "guard";
    case TB_WAIT_NONE: break;
    }
    return "-";
}

tb_events *tb_events_new(const char *path, const int *priority, int n)
{
    if (n < 0 || n > NSPP_MAX_ROBOTS)
        return NULL;
    tb_events *ev = calloc(1, sizeof *ev);
    if (!ev)
        return NULL;
    if (path) {
        ev->f = fopen(path, "w");
        if (!ev->f) {
            free(ev);
            return NULL;
        }
    }
    ev->n = n;
    for (int i = 0; i < n; i++) {
        ev->priority[i] = priority[i];
        ev->r[i].longest_on = -1;
    }
    return ev;
}

/* Priority number of robot index i, for the log (people name robots by priority). */
static int prio(const tb_events *ev, int i) { return i >= 0 && i < ev->n ? ev->priority[i] : -1; }

/* Start one event line: {"t": ..., "tick": ..., "robot": ..., "event": "..." */
static FILE *head(tb_events *ev, long tick, float t, int i, const char *what)
{
    ev->count++;
    if (!ev->f)
        return NULL;
    fprintf(ev->f, "{\"t\": %.3f, \"tick\": %ld, \"robot\": %d, \"event\": \"%s\"", (double)t, tick, prio(ev, i),
            what);
    return ev->f;
}

static void tail(tb_events *ev, FILE *f)
{
    if (f && fputs("}\n", f) == EOF)
        ev->io_error = 1;
}

static void on_field(tb_events *ev, FILE *f, int on)
{
    if (on >= 0)
        fprintf(f, ", \"on\": %d", prio(ev, on));
    else
        fputs(", \"on\": null", f);
}

static void describe(const tb_events *ev, const tb_ev_robot *r, char *out, size_t n)
{
    const int done = r->legs_done >= r->legs_total;
    /* Every leg done but away from its goal (docs/agent.md#parked-robots): not "arrived". */
    const char *aside = done && r->aside ? "aside, " : "";
    if (done && r->aside && r->state && strcmp(r->state, "arrived") == 0 && r->aside_for > 0)
        snprintf(out, n, "parked aside for robot %d", r->aside_for);
    else if (done && r->aside && r->state && strcmp(r->state, "arrived") == 0)
        snprintf(out, n, "parked aside");
    else if (done && !r->aside)
        snprintf(out, n, "arrived");
    else if (r->wait == TB_WAIT_NO_ROUTE && r->wait_on >= 0)
        snprintf(out, n, "%swaiting (no route; nearest higher robot %d)", aside, prio(ev, r->wait_on));
    else if (r->wait != TB_WAIT_NONE && r->wait_on >= 0)
        snprintf(out, n, "%swaiting (%s, for robot %d)", aside, tb_wait_cause_name(r->wait), prio(ev, r->wait_on));
    else if (r->wait != TB_WAIT_NONE)
        snprintf(out, n, "%swaiting (%s)", aside, tb_wait_cause_name(r->wait));
    else
        snprintf(out, n, "%s%s", aside, r->state ? r->state : "driving");
}

static void wait_end(tb_events *ev, long tick, float t, int i, const tb_ev_robot *was)
{
    ev_robot_track *tr = &ev->r[i];
    const float d = t - tr->wait_t0;
    if (d > tr->longest_s) {
        tr->longest_s = d;
        tr->longest_cause = was->wait;
        tr->longest_on = was->wait_on;
    }
    FILE *f = head(ev, tick, t, i, "wait_end");
    if (f) {
        fprintf(f, ", \"cause\": \"%s\"", tb_wait_cause_name(was->wait));
        on_field(ev, f, was->wait_on);
        fprintf(f, ", \"duration_s\": %.3f", (double)d);
    }
    tail(ev, f);
}

void tb_events_robot(tb_events *ev, long tick, float t, int i, const tb_ev_robot *r)
{
    if (!ev || i < 0 || i >= ev->n)
        return;
    ev_robot_track *tr = &ev->r[i];
    tb_ev_robot none;
    memset(&none, 0, sizeof none);
    none.wait_on = -1;
    none.legs_total = r->legs_total;
    none.plan_status = NSPP_OK;
    const tb_ev_robot *p = tr->seen ? &tr->prev : &none;
    FILE *f;

    /* Legs that ended at this step (arrival is found at the start of a step). */
    for (int k = p->legs_done; k < r->legs_done; k++) {
        if ((f = head(ev, tick, t, i, "leg_arrived")))
            fprintf(f, ", \"leg\": %d, \"of\": %d, \"at\": [%.1f, %.1f]", k + 1, r->legs_total, (double)r->pos.x,
                    (double)r->pos.y);
        tail(ev, f);
    }
    /* Waits: a change of cause or of the robot waited for ends one and begins another. */
    const int wait_changed = r->wait != p->wait || (r->wait != TB_WAIT_NONE && r->wait_on != p->wait_on);
    if (wait_changed && p->wait != TB_WAIT_NONE)
        wait_end(ev, tick, t, i, p);
    if (wait_changed && r->wait != TB_WAIT_NONE) {
        tr->wait_t0 = t;
        if ((f = head(ev, tick, t, i, "wait_begin"))) {
            fprintf(f, ", \"cause\": \"%s\"", tb_wait_cause_name(r->wait));
            on_field(ev, f, r->wait_on);
        }
        tail(ev, f);
    }
    /* Yields: a new one (the count rose) or the end of the current one. */
    if (p->yielding && (!r->yielding || r->yields > p->yields)) {
        if ((f = head(ev, tick, t, i, "yield_end")))
            fprintf(f, ", \"duration_s\": %.3f", (double)(t - tr->yield_t0));
        tail(ev, f);
    }
    if (r->yields > p->yields) {
        tr->yield_t0 = t;
        if ((f = head(ev, tick, t, i, "yield_begin"))) {
            if (r->cycle_n > 0) {
                fputs(", \"reason\": \"cycle\", \"cycle\": [", f);
                for (int k = 0; k < r->cycle_n; k++)
                    fprintf(f, "%s%d", k ? ", " : "", prio(ev, r->cycle[k]));
                fputc(']', f);
            } else {
                fputs(", \"reason\": \"stall\", \"cycle\": null", f);
            }
        }
        tail(ev, f);
    }
    /* Planner status: report each change into an error (no route is a wait, above). */
    if (r->plan_status != p->plan_status && r->plan_status != NSPP_OK && r->plan_status != NSPP_ERR_NO_PATH) {
        if (r->plan_status == NSPP_ERR_CAPACITY) {
            if ((f = head(ev, tick, t, i, "capacity"))) {
                if (r->limit)
                    fprintf(f, ", \"limit\": \"%s\", \"value\": %d", r->limit, r->limit_value);
                else
                    fputs(", \"limit\": null, \"value\": null", f);
            }
        } else if ((f = head(ev, tick, t, i, "planner_error"))) {
            fprintf(f, ", \"status\": \"%s\"", nspp_status_str(r->plan_status));
        }
        tail(ev, f);
    }
    /* What it is doing, and since when (for the lines of a failed run). */
    char doing[sizeof tr->doing];
    describe(ev, r, doing, sizeof doing);
    if (!tr->seen || strcmp(doing, tr->doing) != 0) {
        snprintf(tr->doing, sizeof tr->doing, "%s", doing);
        tr->doing_t0 = t;
    }
    if (tr->seen)
        tr->last_dt = t - tr->last_t;
    tr->last_t = t;
    tr->prev = *r;
    tr->seen = 1;
}

/* Which capacity an agent's last plan ran into: the limit its planner names, else its counts against the limits. */
static const char *capacity_hit(const nspp_agent *a, int n_view, int *value)
{
    if (n_view > NSPP_MAX_DISKS) {
        *value = NSPP_MAX_DISKS;
        return "NSPP_MAX_DISKS";
    }
    /* The planner names the limit it ran out of (nspp_planner_capacity). */
    const nspp_capacity_info *ci = nspp_planner_capacity(&a->planner);
    if (ci->limit != NSPP_LIMIT_NONE) {
        *value = (int)nspp_limit_value(ci->limit);
        return nspp_limit_name(ci->limit);
    }
    const nspp_planner_stats *ps = nspp_planner_stats_get(&a->planner);
    if (ps->n_sites >= NSPP_MAX_SITES) {
        *value = NSPP_MAX_SITES;
        return "NSPP_MAX_SITES";
    }
    if (ps->n_vertices >= NSPP_VORONOI_MAX_VERTICES) {
        *value = NSPP_VORONOI_MAX_VERTICES;
        return "NSPP_VORONOI_MAX_VERTICES";
    }
    if (ps->n_kept + ps->n_attach_start + ps->n_attach_goal >= NSPP_GRAPH_MAX_LINKS) {
        *value = NSPP_GRAPH_MAX_LINKS;
        return "NSPP_GRAPH_MAX_LINKS";
    }
    if (ps->n_route > NSPP_MAX_PATH || ps->n_path >= NSPP_MAX_PATH) {
        *value = NSPP_MAX_PATH;
        return "NSPP_MAX_PATH";
    }
    return NULL;
}

/* Index of the robot with priority p, -1 for none (an agent names the robot it waits
 * for by priority; the log by index). */
static int index_of(const tb_events *ev, int p)
{
    for (int i = 0; p > 0 && i < ev->n; i++)
        if (ev->priority[i] == p)
            return i;
    return -1;
}

/* One agent's public state as the log reads it; ag[] holds every robot's agent (index
 * order), for the sector/corridor classification and the wait-for cycle. */
static void agent_event(tb_events *ev, long tick, float t, const nspp_agent *const *ag, int n, int i)
{
    const nspp_agent *r = ag[i];
    tb_ev_robot e;
    memset(&e, 0, sizeof e);
    e.priority = r->def.robot.priority;
    e.pos = r->pos;
    e.legs_done = r->legs_done;
    e.legs_total = r->legs_total;
    /* docs/agent.md#parked-robots: its legs are done, it is not in. */
    e.aside = r->legs_done >= r->legs_total && !nspp_agent_done(r);
    e.aside_for = e.aside ? r->aside_for : 0;
    e.state = nspp_robot_state_str(r->state);
    e.wait_on = -1;
    const int on = index_of(ev, r->waits_for);
    /* The yield was active during this step when it was active after the last one. */
    const int was_yielding = ev->r[i].seen && ev->r[i].prev.yielding;
    if (r->state == NSPP_ROBOT_WAIT_ROUTE) {
        e.wait = TB_WAIT_NO_ROUTE;
        e.wait_on = on;
    } else if (r->state == NSPP_ROBOT_WAIT_SECTOR) {
        e.wait_on = on;
        if (was_yielding) {
            e.wait = TB_WAIT_GUARD;
        } else {
            e.wait = TB_WAIT_SECTOR;
            if (on >= 0 && on < n) {
                const nspp_agent *o = ag[on];
                /* The step decided on these poses: classify again which test held. */
                nspp_avoid_agent a = {r->pos, r->heading_rad, r->def.robot.radius_px, r->def.robot.priority};
                nspp_avoid_agent b = {o->pos, o->heading_rad, o->def.robot.radius_px, o->def.robot.priority};
                if (nspp_avoid_classify(&r->def.avoid, &a, &b) == NSPP_AVOID_CORRIDOR)
                    e.wait = TB_WAIT_CORRIDOR;
            }
        }
    }
    e.yielding = r->yield_left_s > 0.0f;
    e.yields = r->yields;
    if (ev->r[i].seen && r->yields > ev->r[i].prev.yields) {
        /* The wait-for cycle through this robot, if the yield breaks one. */
        int v = on, k = 0;
        e.cycle[k++] = i;
        while (v >= 0 && v < n && v != i && k < NSPP_MAX_ROBOTS) {
            e.cycle[k++] = v;
            v = index_of(ev, ag[v]->waits_for);
        }
        e.cycle_n = v == i ? k : 0;
    }
    e.plan_status = r->plan_status;
    if (r->plan_status == NSPP_ERR_CAPACITY) {
        nspp_disk tmp[NSPP_MAX_DISKS];
        e.limit = capacity_hit(r, nspp_agent_view(r, tmp, NSPP_MAX_DISKS), &e.limit_value);
    }
    tb_events_robot(ev, tick, t, i, &e);
}

void tb_events_agents(tb_events *ev, long tick, float t, const nspp_agent *agents, int n)
{
    if (!ev)
        return;
    const nspp_agent *ag[NSPP_MAX_ROBOTS];
    const int m = n < ev->n ? n : ev->n;
    for (int i = 0; i < m; i++)
        ag[i] = &agents[i];
    for (int i = 0; i < m; i++)
        agent_event(ev, tick, t, ag, m, i);
}

void tb_events_fleet(tb_events *ev, long tick, float t, const nspp_fleet *f)
{
    if (!ev)
        return;
    const nspp_agent *ag[NSPP_MAX_ROBOTS];
    const int m = nspp_fleet_count(f) < ev->n ? nspp_fleet_count(f) : ev->n;
    for (int i = 0; i < m; i++)
        ag[i] = nspp_fleet_agent(f, i);
    for (int i = 0; i < m; i++)
        agent_event(ev, tick, t, ag, m, i);
}

void tb_events_contacts(tb_events *ev, long tick, float t, const tb_contact *c, int n)
{
    if (!ev)
        return;
    static const char *const what[] = {"robot", "obstacle", "boundary", "mover"};
    for (int k = 0; k < n; k++) {
        FILE *f = head(ev, tick, t, c[k].robot, c[k].begin ? "contact_begin" : "contact_end");
        if (f) {
            const int kind = (int)c[k].other;
            fprintf(f, ", \"with\": \"%s\", \"other\": ", kind >= 0 && kind < 4 ? what[kind] : "?");
            if (c[k].other == TB_BODY_ROBOT)
                fprintf(f, "%d", prio(ev, c[k].other_index));
            else if (c[k].other == TB_BODY_WALL)
                fputs("null", f);
            else
                fprintf(f, "%d", c[k].other_index);
            fprintf(f, ", \"point\": [%.1f, %.1f]", (double)c[k].point_px.x, (double)c[k].point_px.y);
        }
        tail(ev, f);
    }
}

void tb_events_summary(const tb_events *ev, int i, tb_ev_summary *out)
{
    memset(out, 0, sizeof *out);
    out->longest_on = -1;
    if (!ev || i < 0 || i >= ev->n)
        return;
    const ev_robot_track *tr = &ev->r[i];
    out->longest_wait_s = tr->longest_s;
    out->longest_cause = tr->longest_cause;
    out->longest_on = tr->longest_on;
    const float end = tr->last_t + tr->last_dt; /* the last tick lasted until here */
    if (tr->seen && tr->prev.wait != TB_WAIT_NONE && end - tr->wait_t0 > out->longest_wait_s) {
        out->longest_wait_s = end - tr->wait_t0;
        out->longest_cause = tr->prev.wait;
        out->longest_on = tr->prev.wait_on;
    }
    snprintf(out->doing, sizeof out->doing, "%s", tr->doing);
    out->doing_s = tr->seen ? end - tr->doing_t0 : 0.0f;
    out->pos = tr->prev.pos;
}

long tb_events_count(const tb_events *ev) { return ev ? ev->count : 0; }

int tb_events_close(tb_events *ev)
{
    if (!ev)
        return 0;
    int rc = ev->io_error ? -1 : 0;
    if (ev->f && fclose(ev->f) != 0)
        rc = -1;
    free(ev);
    return rc;
}
