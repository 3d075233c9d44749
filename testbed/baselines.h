/* Baseline multi-robot navigation methods for comparison with NSPP (paper §4.2):
 * SDA and ROA (Ali, Rashid, Frasca, Fortuna 2016, ref. [33]; documented
 * reconstructions) and ORCA (van den Berg et al. 2011). Host only.
 *
 * Contract used by the testbed run loop (testbed/run.c): each tick the loop fills one
 * tb_agent per robot from the physics, calls tb_baseline_step, and drives the wheels. */
#ifndef TB_BASELINES_H
#define TB_BASELINES_H

#include <stdbool.h>
#include <nspp/fleet.h>

typedef enum tb_method {
    TB_METHOD_NSPP = 0,
    TB_METHOD_SDA,
    TB_METHOD_ROA,
    TB_METHOD_ORCA,
    TB_METHOD_COUNT
} tb_method;

/* "nspp", "sda", "roa", "orca". Returns 0 and sets *m, or -1 for an unknown name. */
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
} tb_agent;

/* Per-run state a method may keep between ticks (symmetry breakers, modes). */
typedef struct tb_baseline_state {
    int n;
    int mode[NSPP_MAX_ROBOTS];
    float memo[NSPP_MAX_ROBOTS][4];
    unsigned tick;
} tb_baseline_state;

void tb_baseline_reset(tb_baseline_state *st, int n);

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

/* Most half-planes one robot gets (one per other robot). */
#define TB_ORCA_MAX_LINES NSPP_MAX_ROBOTS

/* ORCA half-planes of agent i against every other agent within reach of the time
 * horizon: velocity obstacle truncated by tau, u/2 responsibility against moving
 * robots, all of it against parked ones (arrived). dt is the tick (for overlapping
 * pairs). Writes at most n - 1 entries to out and returns the count. */
int tb_orca_halfplanes(const tb_agent *agents, int n, int i, float dt, tb_halfplane *out);

/* ORCA's linear program: the velocity within |v| <= vmax closest to pref inside every
 * half-plane (2-D LP, incremental). When they have no common point, the velocity that
 * minimises the largest violation (the 3-D LP of van den Berg et al.). n is capped at
 * TB_ORCA_MAX_LINES. Returns 0 when the 2-D LP was feasible, 1 when the fallback ran. */
int tb_orca_solve(const tb_halfplane *h, int n, float vmax, nspp_vec pref, nspp_vec *out);

#endif
