/* Internal to the baselines module (baselines.c, baselines_route.c, baselines_whca.c):
 * the map-dependent state behind tb_baseline_state.ext. */
#ifndef TB_BASELINES_INT_H
#define TB_BASELINES_INT_H

#include <math.h>
#include <nspp/geom.h>
#include <nspp/planner.h>

#include "baselines.h"

/* One robot's global route: planned on the static map from where it was to its leg's
 * goal; `k` is the point it heads for. */
typedef struct tb_route_state {
    nspp_path path;
    int k;
    nspp_vec goal;    /* the goal it was planned for */
    bool valid;
    float plan_time_s;
    int parked;       /* robots parked when it was planned */
} tb_route_state;

typedef struct tb_whca tb_whca;

/* A scripted moving obstacle (the fleet's rule: back and forth along its polyline). */
typedef struct tb_mover {
    nspp_mover_def def;
    float length_px, s_px, dir;
    nspp_vec pos, vel;
} tb_mover;

/* Advance a mover by dt; a copy advanced unit by unit predicts it (WHCA). */
void tb_mover_advance(tb_mover *m, float dt);

struct tb_baseline_ext {
    nspp_map map;          /* copy; polygons caller-owned (a made-up map has none) */
    float margin_px;
    int cell_px;
    bool routes;           /* the map has obstacles: SDA, ROA, ORCA follow routes */
    int n_radii;
    float radius[NSPP_MAX_ROBOTS];
    nspp_planner *planner[NSPP_MAX_ROBOTS];
    int planner_of[NSPP_MAX_ROBOTS];
    tb_route_state route[NSPP_MAX_ROBOTS];
    tb_edge *edges;
    int n_edges;
    float time_s;          /* simulated time of the run (sum of the ticks) */
    int n_movers;
    tb_mover movers[NSPP_MAX_MOVERS];
    tb_whca *whca;
};

static inline nspp_vec bl_v(float x, float y)
{
    nspp_vec r = {x, y};
    return r;
}
static inline nspp_vec bl_add(nspp_vec a, nspp_vec b) { return bl_v(a.x + b.x, a.y + b.y); }
static inline nspp_vec bl_sub(nspp_vec a, nspp_vec b) { return bl_v(a.x - b.x, a.y - b.y); }
static inline nspp_vec bl_scale(nspp_vec a, float s) { return bl_v(a.x * s, a.y * s); }
static inline float bl_dot(nspp_vec a, nspp_vec b) { return a.x * b.x + a.y * b.y; }
static inline float bl_det(nspp_vec a, nspp_vec b) { return a.x * b.y - a.y * b.x; }
static inline float bl_len(nspp_vec a) { return sqrtf(bl_dot(a, a)); }
static inline nspp_point bl_pt(nspp_vec a)
{
    nspp_point p = {(int32_t)lrintf(a.x), (int32_t)lrintf(a.y)};
    return p;
}

/* The static grid of robot i's planner: segments free at radius + margin. */
const nspp_grid *tb_route_grid(const tb_baseline_ext *x, int i);
bool tb_route_segment_free(const tb_baseline_ext *x, int i, nspp_vec a, nspp_vec b);
/* Smallest distance from the segment a-b to any obstacle edge (px; INFINITY: none). */
float tb_edges_clearance(const tb_baseline_ext *x, nspp_vec a, nspp_vec b);

/* Where robot a (index i of the n robots `all`) heads now on its route: the next
 * route point, or its goal. The route is planned on the static map with the parked
 * robots as disks. A point counts as passed when the one after it is in sight or the
 * robot is within reach_px of it. *final: the point is the leg's goal. Replans when the
 * goal changed, the robot strayed (its next point no longer in sight) or another robot
 * parked. */
nspp_vec tb_route_target(tb_baseline_ext *x, int i, const tb_agent *a, const tb_agent *all, int n, float reach_px,
                         bool *final);

/* Drive towards a desired velocity (baselines.c): turn towards it, forward speed its
 * projection on the heading (never backwards), wheels within +-speed. */
nspp_wheels tb_drive_velocity(const tb_agent *a, nspp_vec vd, float dt);

/* ORCA on the unicycle: the controlled point lies this many radii ahead of the axle;
 * its disk (radius 1 + TB_ORCA_OFFSET radii) contains the body. */
#define TB_ORCA_OFFSET 0.5f

/* WHCA (baselines_whca.c). Its planner grids (move tests) keep this much more than
 * radius + margin from static obstacles: the tracking error of the unicycle. */
#define TB_WHCA_STATIC_PAD_PX 6.0f
int tb_whca_init(tb_baseline_ext *x, int n, char *err, size_t err_len);
void tb_whca_free(tb_whca *w);
void tb_whca_step(tb_baseline_ext *x, const tb_agent *ag, int n, float dt, nspp_wheels *out);

#endif
