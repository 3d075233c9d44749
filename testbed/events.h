/* The event log of a run (docs/events.md): per-robot state is compared between ticks
 * and every change becomes one JSON line (--events FILE): contacts, waits with their
 * cause and the robot waited for, yields with the cycle they break, legs, planner
 * errors, capacity hits. The same bookkeeping gives the summary's longest wait per
 * robot and, for a failed run, what each robot that did not arrive was doing last. */
#ifndef TB_EVENTS_H
#define TB_EVENTS_H

#include <stdio.h>
#include <nspp/config.h>
#include <nspp/fleet.h>
#include "physics.h"

/* Why a robot stands still. */
typedef enum tb_wait_cause {
    TB_WAIT_NONE = 0,
    TB_WAIT_SECTOR,    /* a lower robot in its sector (paper Eq. 6) */
    TB_WAIT_CORRIDOR,  /* a lower robot in its forward corridor (docs/paper.md#side-corridor) */
    TB_WAIT_NO_ROUTE,  /* no route in its view this tick */
    TB_WAIT_GUARD      /* yielding: the contact guard stopped this tick's motion */
} tb_wait_cause;

/* "sector", "corridor", "no_route", "guard" ("-" for none). */
const char *tb_wait_cause_name(tb_wait_cause c);

/* What the log reads of one robot after a controller step. tb_events_fleet fills it
 * from the fleet's public robot state; another controller fills it itself. */
typedef struct tb_ev_robot {
    int priority;
    nspp_vec pos;
    int legs_done, legs_total;
    int aside;                  /* 1: every leg done but away from its goal, letting a peer by */
    int aside_for;              /* ... priority of the peer it stepped aside for (0: none known) */
    const char *state;          /* nspp_robot_state_str, or "driving" for a baseline */
    tb_wait_cause wait;         /* TB_WAIT_NONE while moving */
    int wait_on;                /* robot (index, priority order) it waits for; -1 none */
    int yielding;               /* 1 while it resolves a waiting chain */
    int yields;                 /* yields started so far: an increase starts a yield */
    int cycle_n;                /* at a new yield: the wait-for cycle it breaks (indices, from */
    int cycle[NSPP_MAX_ROBOTS]; /* this robot on); 0: a stall, no cycle */
    nspp_status plan_status;    /* last planner status (NSPP_OK for a baseline) */
    const char *limit;          /* plan_status NSPP_ERR_CAPACITY: the capacity hit, else NULL */
    int limit_value;            /* its compile-time value */
} tb_ev_robot;

typedef struct tb_events tb_events;

/* A log for n robots (priority numbers in priority order; the physics adds robots in
 * that order). path NULL: no file, the summary bookkeeping only. NULL on allocation
 * failure or when path cannot be opened (errno says why). */
tb_events *tb_events_new(const char *path, const int *priority, int n);

/* Robot i's state after the controller step of `tick`, at time_s (before its motion).
 * Call for every robot once per tick, in index order. */
void tb_events_robot(tb_events *ev, long tick, float time_s, int i, const tb_ev_robot *r);

/* tb_events_robot for every robot of the fleet (after nspp_fleet_step). Reads the
 * public nspp_agent fields; the wait cause comes from the state, the avoid def
 * (sector or corridor, nspp_avoid_classify) and whether it was yielding. */
void tb_events_fleet(tb_events *ev, long tick, float time_s, const nspp_fleet *f);
/* The same for the testbed's one agent per robot (agents[i] is robot index i). */
void tb_events_agents(tb_events *ev, long tick, float time_s, const nspp_agent *agents, int n);

/* Contacts reported by tb_physics_take_contacts during the physics step of `tick`,
 * which ends at time_s. */
void tb_events_contacts(tb_events *ev, long tick, float time_s, const tb_contact *c, int n);

/* Per robot, for the summary: the longest wait (s, cause, robot index waited for or -1;
 * an ongoing wait counts up to the last tick) and what it was doing last ("waiting
 * (sector, for robot 3)", "driving", ...) for how long. 0 s and TB_WAIT_NONE when it
 * never waited. */
typedef struct tb_ev_summary {
    float longest_wait_s;
    tb_wait_cause longest_cause;
    int longest_on;
    char doing[96];
    float doing_s;
    nspp_vec pos;
} tb_ev_summary;
void tb_events_summary(const tb_events *ev, int i, tb_ev_summary *out);

/* Events written so far. */
long tb_events_count(const tb_events *ev);

/* Close the file and free. Returns 0, or -1 when writing failed. NULL is fine. */
int tb_events_close(tb_events *ev);

#endif
