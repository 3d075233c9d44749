/* Baseline multi-robot navigation methods for comparison with NSPP (paper §4.2):
 * SDA and ROA (Ali, Rashid, Frasca, Fortuna 2016, ref. [33]; documented
 * reconstructions), ORCA (van den Berg et al. 2011) with static obstacles as ORCA
 * obstacle constraints, and WHCA (windowed space-time prioritized planning with a
 * reservation table, after Silver 2005). On a map with obstacles SDA, ROA and ORCA
 * follow a global shortest route on the static map (the library's planner with no
 * robot in view). docs/baselines.md. Host only.
 *
 * Contract used by the testbed run loop (testbed/run_baseline.c): once per run
 * tb_baseline_reset, then tb_baseline_set_map with the static map; each tick the loop
 * fills one tb_agent per robot from the physics, calls tb_baseline_step, and drives the
 * wheels; at the end tb_baseline_free. */
#ifndef TB_BASELINES_H
#define TB_BASELINES_H

#include <stdbool.h>
#include <stddef.h>
#include <nspp/fleet.h>
#include <nspp/map.h>

typedef enum tb_method {
    TB_METHOD_NSPP = 0,
    TB_METHOD_SDA,
    TB_METHOD_ROA,
    TB_METHOD_ORCA,
    TB_METHOD_WHCA,
    TB_METHOD_COUNT
} tb_method;

/* "nspp", "sda", "roa", "orca", "whca". Returns 0 and sets *m, or -1 for an unknown name. */
int tb_method_parse(const char *name, tb_method *m);
const char *tb_method_name(tb_method m);
/* One line for the summary, e.g. "SDA (reconstruction of Ali et al. 2016)". */
const char *tb_method_label(tb_method m);

/* One robot as a baseline controller sees it. */
typedef struct tb_agent {
    nspp_vec pos;        /* px */
    float heading_rad;
    nspp_vec vel;        /* px/s, measured */
    float radius_px;
    float speed_px_s;    /* preferred / maximum forward speed */
    nspp_vec goal;       /* current leg's target */
    int priority;        /* 1 = highest (ignored by the reciprocal methods) */
    bool arrived;        /* parked at its goal: others treat it as a static disk */
    bool mover;          /* a scripted moving obstacle (set by the module, never controlled) */
} tb_agent;

/* Map-dependent state (routes, planners, ORCA obstacle edges, WHCA's grid and
 * reservation table): heap memory made by tb_baseline_set_map (testbed/baselines_int.h). */
typedef struct tb_baseline_ext tb_baseline_ext;

/* Per-run state a method may keep between ticks (symmetry breakers, modes). */
typedef struct tb_baseline_state {
    int n;
    int mode[NSPP_MAX_ROBOTS];
    float memo[NSPP_MAX_ROBOTS][4];
    unsigned tick;
    tb_baseline_ext *ext; /* NULL: no map (free space; WHCA makes one around the robots) */
} tb_baseline_state;

/* A state for n robots with no map (it owns no memory yet). */
void tb_baseline_reset(tb_baseline_state *st, int n);

/* The static world a baseline sees: the map (obstacles and boundary; must outlive the
 * state) and the clearance rules of its global route (the scenario's nspp.margin and
 * nspp.cell, as NSPP's planner uses them). */
typedef struct tb_baseline_world {
    const nspp_map *map;
    float margin_px;
    int cell_px;
    tb_method method; /* WHCA builds its grid and tables only for TB_METHOD_WHCA */
} tb_baseline_world;

/* Give the state its map: one library planner per robot radius (radius_px[0..n-1]) on
 * the static map for the global routes, the ORCA obstacle edges, WHCA's grid. Returns 0,
 * or -1 with one line in err (a planner rejected the map, WHCA's grid over its
 * capacity, out of memory). Call after tb_baseline_reset; release with tb_baseline_free. */
int tb_baseline_set_map(tb_baseline_state *st, const tb_baseline_world *w, const float *radius_px, int n,
                        char *err, size_t err_len);

/* The map's scripted moving obstacles (defs and their paths must outlive the state):
 * the baselines move them as the fleet does (walk the polyline back and forth, before
 * the robots' tick) and see them as moving disks (ORCA: full responsibility; WHCA:
 * their scripted positions over the window are reserved). Call after
 * tb_baseline_set_map. Returns 0, or -1 for more than NSPP_MAX_MOVERS. */
int tb_baseline_set_movers(tb_baseline_state *st, const nspp_mover_def *defs, int n);
int tb_baseline_mover_count(const tb_baseline_state *st);
/* Current disk of mover k (after the last tb_baseline_step). */
nspp_disk tb_baseline_mover(const tb_baseline_state *st, int k);

/* Release what tb_baseline_set_map (or WHCA without a map) allocated. Safe on a reset
 * state; the state is reset afterwards. */
void tb_baseline_free(tb_baseline_state *st);

/* Compute wheel speeds for every agent for this tick (dt seconds). Arrived agents get
 * zero wheels. Half axle length l = radius (as in the NSPP control law). */
void tb_baseline_step(tb_method m, tb_baseline_state *st, const tb_agent *agents, int n,
                      float dt, nspp_wheels *out);

/* ---- Extensions (owned by the baselines module; the run loop needs none of them). */

/* Wheel speeds of a forward speed v (px/s) and turn rate w (rad/s, counter-clockwise)
 * for half axle l (px): vl = v - l w, vr = v + l w. */
nspp_wheels tb_wheels_of(float v_px_s, float w_rad_s, float half_axle_px);

/* ORCA half-plane: velocities v with (v - point) . normal >= 0 are allowed; normal is a
 * unit vector. px/s. */
typedef struct tb_halfplane {
    nspp_vec point;
    nspp_vec normal;
} tb_halfplane;

/* Most half-planes tb_orca_solve takes (one per other robot). */
#define TB_ORCA_MAX_LINES NSPP_MAX_ROBOTS
/* Most obstacle half-planes one robot gets (obstacle edges within reach), and most
 * half-planes tb_orca_solve_hard takes. */
#define TB_ORCA_MAX_OBST_LINES 96
#define TB_ORCA_MAX_ALL_LINES (TB_ORCA_MAX_OBST_LINES + NSPP_MAX_ROBOTS + NSPP_MAX_MOVERS + 4)

/* ORCA half-planes of agent i against every other agent within reach of the time
 * horizon: velocity obstacle truncated by tau, u/2 responsibility against moving
 * robots, all of it against parked ones (arrived) and scripted movers (mover). dt is the tick (for overlapping
 * pairs). Writes at most n - 1 entries to out and returns the count. */
int tb_orca_halfplanes(const tb_agent *agents, int n, int i, float dt, tb_halfplane *out);

/* ORCA's linear program: the velocity within |v| <= vmax closest to pref inside every
 * half-plane (2-D LP, incremental). When they have no common point, the velocity that
 * minimises the largest violation (the 3-D LP of van den Berg et al.). n is capped at
 * TB_ORCA_MAX_LINES. Returns 0 when the 2-D LP was feasible, 1 when the fallback ran. */
int tb_orca_solve(const tb_halfplane *h, int n, float vmax, nspp_vec pref, nspp_vec *out);

/* The same with the first n_hard half-planes hard (the obstacle lines): the fallback
 * minimises the largest violation of the others only, as in van den Berg et al. §5.2.
 * Obstacle lines always admit the zero velocity, so they are never infeasible
 * together. n is capped at TB_ORCA_MAX_ALL_LINES. */
int tb_orca_solve_hard(const tb_halfplane *h, int n, int n_hard, float vmax, nspp_vec pref, nspp_vec *out);

/* One static obstacle edge as ORCA sees it: the segment a-b (px). */
typedef struct tb_edge {
    nspp_vec a, b;
} tb_edge;

/* ORCA obstacle half-planes of a disk at pos (radius radius_px, current velocity vel,
 * px/s) against the capsules of radius radius_px around every edge within reach of
 * the obstacle time horizon tau_s at speed vmax: the velocity obstacle of a capsule,
 * truncated by tau_s, is convex, and each half-plane is its supporting line at the
 * point nearest to vel, so every allowed velocity held for tau_s keeps the disk out of
 * the capsule. Overlapping a capsule already: no velocity towards the edge. The zero
 * velocity satisfies every one. Writes at most max_out entries (nearest edges first)
 * and returns the count. */
int tb_orca_obstacle_halfplanes(nspp_vec pos, nspp_vec vel, float radius_px, float vmax, float tau_s,
                                const tb_edge *edges, int n_edges, tb_halfplane *out, int max_out);

/* ---- Global route (SDA, ROA, ORCA on a map with obstacles). */

/* The route robot i follows now (after tb_baseline_step): its points and the index of
 * the point it is heading for. NULL when it has none (no map or no obstacles). */
const nspp_path *tb_baseline_route(const tb_baseline_state *st, int i, int *next);

/* Static obstacle edges of the state's map (polygons and the walls of a rectangular
 * world) as ORCA sees them. */
const tb_edge *tb_baseline_edges(const tb_baseline_state *st, int *n);

/* ---- WHCA: space-time prioritized planning (testbed/baselines_whca.c). */

/* Plan-time units of one WHCA plan window and of its replanning period. */
#define TB_WHCA_WINDOW 64
#define TB_WHCA_REPLAN 16

/* The last WHCA plan: robot i's planned centre at unit t = 0 .. TB_WHCA_WINDOW (linear
 * in between), the unit's length in s, the planned disk radius (robot radius plus the
 * pad) and whether robot i had a plan (parked robots have none). Returns false when no
 * WHCA plan exists. */
bool tb_whca_plan(const tb_baseline_state *st, int i, nspp_vec *pos_out, float *unit_s, float *radius_px);

/* WHCA's counters: replanning rounds, robot plans, plans that found nothing (the robot
 * then holds its place), searches that hit the node capacity. */
typedef struct tb_whca_stats {
    long rounds, plans, failed, capacity;
} tb_whca_stats;
tb_whca_stats tb_whca_stats_get(const tb_baseline_state *st);

#endif
