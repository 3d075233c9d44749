/* One scenario run on Box2D physics: the single-run loop of the testbed (used by main
 * and by the sweep's worker processes), its metrics, the summary table and JSON. */
#ifndef TB_RUN_H
#define TB_RUN_H

#include <stdio.h>
#include <nspp/config.h>
#include <nspp/agent.h>
#include "baselines.h"
#include "physics.h"
#include "scenario.h"

typedef struct tb_run_opts {
    const char *frames_dir; /* NULL: no frames. Created (mkdir -p) once the run starts */
    int every;              /* a frame every N ticks (>= 1; default 10) */
    int view;               /* priority of the robot whose GVD is drawn; 0: default (2, else 1); -1: none */
    int steps;              /* > 0: overrides the scenario's tick budget */
    int method;             /* -1: the scenario's method; else a tb_method */
    int quiet;              /* 1: no progress or warnings on stderr (errors still) */
    const char *events_path; /* NULL: no event log; else one JSON object per line (docs/events.md) */
    const char *anim_path;   /* NULL: no animation; else an animated GIF of the frames (every N ticks) */
} tb_run_opts;

tb_run_opts tb_run_opts_default(void);

/* Legs whose lengths are kept per robot (the rest only add to length_px). */
#define TB_LEGS_MAX 64

typedef struct tb_robot_result {
    int priority;
    float length_px;      /* trajectory length over every leg, px (physics positions) */
    float arrival_s;      /* time the last leg ended; < 0: did not arrive */
    int legs_done, legs_total;
    int round_trips;      /* as asked; trips done = legs_done / 2 when > 0 */
    int sector_waits, route_waits, yields; /* events, from the fleet (0 for baselines) */
    float sector_wait_s, route_wait_s;
    int n_legs;                       /* legs with a recorded length (<= TB_LEGS_MAX) */
    float leg_len_px[TB_LEGS_MAX];    /* trajectory length of each finished leg, px */
    float longest_wait_s;             /* longest uninterrupted wait (0: never waited) */
    char longest_wait_cause[16];      /* "sector", "corridor", "no_route", "guard"; "-" */
    int longest_wait_on;              /* priority of the robot waited for; -1 none */
    char doing[96];                   /* what it was doing at the end ("waiting (sector, for robot 3)") */
    float doing_s;                    /* ... for this long, s */
    nspp_vec end_pos;                 /* where it was at the end, px */
    int guard_stops;                  /* the agent's safety guard stopped it (nspp) */
    int lost_events;                  /* peers it lost (silent past max_msg_age_s) */
    float arrive_err_px;              /* true distance from its goal when it declared arrival; < 0: none */
    int stalled;                      /* 1: the stall fault stopped it (faults) */
    float tis_s[NSPP_TIS_COUNT + 1];  /* time in state before arrival, s (tis.h; NaN: unknown) */
} tb_robot_result;

typedef struct tb_result {
    char name[TB_NAME_MAX];
    tb_method method;
    int n;                              /* robots, priority order */
    tb_robot_result robots[NSPP_MAX_ROBOTS];
    int arrived;                        /* robots that finished all legs */
    float atl_px, mtl_px;               /* paper Eq. 7, Eq. 8 */
    float makespan_s;                   /* last arrival (or the time simulated when not all arrived) */
    int steps, steps_max;
    float time_s;                       /* simulated */
    double wall_s;
    tb_collisions collisions;           /* Box2D begin-contact events per body pair */
    float min_clear_rr_px;              /* smallest robot-robot surface gap (geometry); < 0 overlap;
                                         * INFINITY when there is no pair (one robot): printed "-", JSON null */
    float min_clear_ro_px;              /* smallest robot-obstacle/boundary/mover gap (INFINITY: none) */
    long n_plans;                       /* planner calls timed (nspp) */
    double plan_mean_ms, plan_p99_ms, plan_max_ms;
    double step_mean_ms;                /* whole fleet step (or baseline step) per tick */
    int capacity_warnings;              /* fleet steps that returned NSPP_ERR_CAPACITY */
    char capacity_detail[160];          /* the last one: "sites: 824 needed, NSPP_MAX_SITES 512" */
    int frames;                         /* PNGs written (final.png included) */
    int anim_frames;                    /* frames in the --anim GIF */
    long events;                        /* events logged (with --events: lines written) */
    int stalled;                        /* stopped early: nothing moved for 60 s simulated */
    int ok;                             /* every robot arrived (a stalled one excused) and no collision */
    char faults[512];                   /* what was injected ("none"; docs/faults.md) */
    int stalled_robots;                 /* robots stopped by the stall fault */
    float est_err_px;                   /* largest distance between a pose an agent stepped on (its
                                         * estimate, nspp under faults) and the truth then, px */
    char error[TB_ERR_MAX];             /* status 2/3: the one-line message */
} tb_result;

/* Run sc with opts. Returns 0 (every robot arrived, all trips, no collision), 1 (ran,
 * but not), 2 (the scenario was rejected by the library: message in res->error and on
 * stderr; nothing written), 3 (system error: frames directory, out of memory).
 * res is filled for 0 and 1. */
int tb_run(const tb_scenario *sc, const tb_run_opts *opts, tb_result *res);

/* The summary table a person reads (stdout by default). */
void tb_result_print(FILE *out, const tb_scenario *sc, const tb_result *res);

/* The same as JSON. Returns 0 or -1 (I/O error). */
int tb_result_write_json(const char *path, const tb_scenario *sc, const tb_result *res);

#endif
