/* Internal to the run loop: the state of one run and the driver interface behind which
 * the NSPP fleet and the baselines sit.
 *   run.c           tb_run: set-up, the tick loop, metrics, frames
 *   run_nspp.c      the NSPP driver: one agent per robot on a simulated bus
 *   run_baseline.c  the baseline driver: tb_baseline_step (SDA, ROA, ORCA, WHCA)
 *   run_summary.c   tb_result_print, tb_result_write_json */
#ifndef TB_RUN_INT_H
#define TB_RUN_INT_H

#include <nspp/agent.h>
#include <nspp/planner.h>

#include "anim.h"
#include "bus.h"
#include "events.h"
#include "render.h"
#include "run.h"
#include "tis.h"

#define TB_PI_F 3.14159265358979323846f

/* A growable array of points: a robot's trail. */
typedef struct tb_vec_buf {
    nspp_vec *v;
    int n, cap;
} tb_vec_buf;

/* The planner calls of a run, timed by the NSPP driver's phase hook. */
typedef struct tb_plan_timer {
    double *t;      /* per-plan durations, s */
    long n, cap;
    double start;   /* start of the plan in progress */
    double floor_s; /* start of the current fleet step: a plan never starts before it */
    int in_plan;
} tb_plan_timer;

typedef struct tb_run_driver tb_run_driver;

/* One run. Fields marked nspp or baselines are their driver's; the rest the loop's. */
typedef struct tb_run_state {
    const tb_run_driver *drv;       /* the method's driver (tb_run_nspp or tb_run_baseline) */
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
    float half_axle_px[NSPP_MAX_ROBOTS]; /* l of the wheel law, px (set by the driver) */
    tb_vec_buf trail[NSPP_MAX_ROBOTS];
    tb_plan_timer pt;
    tb_renderer *rd;
#if NSPP_PLANNER_FLOOR
    nspp_floor *floors;             /* floors[i]: agent i's static layer, shared by the later agents of its radius */
#endif
    nspp_planner *view_planner;     /* frames: GVD of the chosen robot */
    int view_index;                 /* -1: none */
    nspp_vec *gvd_edges;
    nspp_vec *nav;
    float time_s;
    tb_events *ev;                  /* event log and the summary's wait bookkeeping */
    tb_anim *anim;                  /* --anim */
    int legs_seen[NSPP_MAX_ROBOTS];   /* legs finished at the last note_legs */
    float leg_from[NSPP_MAX_ROBOTS];  /* length_px when the current leg began */
} tb_run_state;

/* A method's side of the run loop. tb_run calls them in this order: setup once; per
 * tick, tick, events, then after the physics step sense for every robot, arrived for
 * each robot that just finished, all_in; result for every robot at the end; free always.
 * Frames call frame_robot per robot and view; view_init once frames are on. Optional
 * entries are NULL when the method has nothing to do there. */
struct tb_run_driver {
    /* The robots at their starts: s->n, s->order, s->pos, s->heading, s->half_axle_px,
     * s->map. Returns 0, 2 (rejected) or 3 (no memory) with s->res->error set. */
    int (*setup)(tb_run_state *s);
    /* Every robot's wheel speeds for this tick. Returns 0, or -1: stop the run
     * (s->res->error says why). */
    int (*tick)(tb_run_state *s, float dt, nspp_wheels *w);
    /* Legs robot i has finished; *total: legs it has to do. */
    int (*legs)(const tb_run_state *s, int i, int *total);
    /* The moving obstacles where they are now, into out; returns how many. */
    int (*movers)(const tb_run_state *s, nspp_disk *out);
    /* This tick's state of every robot into the event log. */
    void (*events)(tb_run_state *s, int t);
    /* Optional: robot i's new pose (s->pos[i], s->heading[i]) reaches its controller. */
    void (*sense)(tb_run_state *s, int i);
    /* Optional: robot i has just finished its last leg. */
    void (*arrived)(tb_run_state *s, int i);
    /* Optional: 1 when every robot is in now, after marking the last legs done and
     * their arrival times; the run then ends. */
    int (*all_in)(tb_run_state *s, float *arrival);
    /* Robot i's goal, path, waiting and sector in a frame. */
    void (*frame_robot)(const tb_run_state *s, int i, tb_frame_robot *b);
    /* Optional: choose the robot whose view frames draw (s->view_index) and its planner. */
    void (*view_init)(tb_run_state *s);
    /* Optional: that robot's GVD, navigation points and view disks (into vdisks) in f. */
    void (*view)(tb_run_state *s, tb_frame *f, nspp_disk *vdisks);
    /* Robot i's counters in the result (legs, waits, guard stops ...). */
    void (*result)(tb_run_state *s, int i, tb_robot_result *rr);
    /* Everything setup allocated. */
    void (*free)(tb_run_state *s);
};

extern const tb_run_driver tb_run_nspp;
extern const tb_run_driver tb_run_baseline;

/* Shared by the drivers (run.c). */
double tb_run_now_s(void);
void tb_run_set_error(tb_result *res, const char *fmt, const char *a, const char *b);
/* s->order: the scenario's robots by ascending priority number; sets s->n. */
void tb_run_sort_by_priority(tb_run_state *s);

#endif
