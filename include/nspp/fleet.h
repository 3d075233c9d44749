/// @file fleet.h
/// All robots, one control tick: N agents (agent.h, one per robot, each with its own
/// planner and peer table) on an ideal message bus: every message is encoded and decoded
/// (msg.h) and delivered to every other robot at once, with exact poses, no delay and no
/// loss. Also scripted moving obstacles (observed by every agent as disks with their
/// scripted velocity) and a kinematic integrator for tests and simulation.
///
/// The fields and calls below are the fleet's contract (tests and callers of the
/// centralised API code against them); the module may add fields and calls. The testbed
/// runs agents directly (testbed/bus.c) and uses only the movers from here.
#ifndef NSPP_FLEET_H
#define NSPP_FLEET_H

#include <nspp/types.h>
#include <nspp/agent.h>

/* nspp_wheels (px/s, v = (vr + vl)/2, w = (vr - vl)/(2 l)) lives in control.h;
 * nspp_robot_def and nspp_robot_state in agent.h and msg.h. */

/// A scripted moving obstacle: a disk walking a polyline back and forth.
typedef struct nspp_mover_def {
    float radius_px;
    const nspp_point *path; ///< caller-owned polyline, 1 ... NSPP_MAX_MOVER_POINTS points
    int n;
    float speed_px_s;       ///< >= 0
} nspp_mover_def;

/// Tunables of the fleet; fill with nspp_fleet_def_default() and change fields by name.
typedef struct nspp_fleet_def {
    const nspp_map *map;            ///< static layout, caller-owned, outlives the fleet (required)
    const nspp_robot_def *robots;   ///< caller-owned, any order (sorted by priority at init)
    int n_robots;                   ///< 0 ... NSPP_MAX_ROBOTS
    const nspp_mover_def *movers;   ///< caller-owned, may be NULL when n_movers == 0
    int n_movers;                   ///< 0 ... NSPP_MAX_MOVERS
    /* The tunables below are every agent's (nspp_agent_def, same meaning and defaults). */
    nspp_planner_def planner;       ///< margin, cell, ...; radius is set per robot by the fleet
    nspp_control_def control;       ///< wheel-speed law; half_axle_px is set per robot
    nspp_avoid_def avoid;           ///< sector avoidance (validated at init)
    float arrive_tol_px;            ///< a leg ends when the centre is this close to its goal (default 2 px:
                                    ///< half a 4 px cell, and more than one tick of travel under paper_strict)
    float waypoint_tol_px;          ///< path points closer than this are passed over (default 1 px:
                                    ///< path points are integers, the pose is not)
    bool resolve_chains;            ///< detect and break waiting chains (default true)
    float stall_s;                  ///< a robot stopped by its sector without progress this long yields (default 3 s)
    float cycle_s;                  ///< a wait-for cycle that persists this long is broken (default 0.5 s)
    float yield_s;                  ///< how long a yield lasts (default 3 s)
    float backoff_max_s;            ///< a yielding robot with no detour reverses at half speed until the
                                    ///< robots it yields to have left, at most this long per yield (default 8 s)
    float progress_px;              ///< getting this much closer to the goal counts as progress (default 4 px)
    float mover_lookahead_s;        ///< views cover each mover's scripted sweep over this horizon (default
                                    ///< 0.5 s): one disk at its position lookahead/2 ahead, radius grown by
                                    ///< speed * lookahead / 2; 0 = its present disk (paper)
    float peer_lookahead_s;         ///< plan around each moving higher peer where it will be this far ahead
                                    ///< (default 0.2 s; 0: where it is; docs/paper.md#peer-lookahead)
    float follow_deg;               ///< every agent's follow_deg (agent.h; default 60 degrees: follow a higher
                                    ///< peer that drives away ahead; 0 off; docs/paper.md#follow-higher)
    bool steer_near_movers;         ///< every agent's steer_near_movers (agent.h; default false)
    bool bounded_view;              ///< every agent's bounded_view (agent.h; default true: a windowed view
                                    ///< holds only the disks that reach the plan's window)
    bool park_aside;                ///< every agent's park_aside (agent.h; default true: a parked robot that
                                    ///< closes a waiting robot's way steps aside, docs/agent.md#parked-robots)
    bool paper_strict;              ///< true: the paper's rules literally: forces control.paper_strict and
                                    ///< avoid.paper_strict, turns off chain resolution and the mover
                                    ///< lookahead (docs/paper.md#forward-speed, #no-overshoot, #side-corridor,
                                    ///< #waiting-chains); the planner's own fixes follow planner.paper_strict
} nspp_fleet_def;

/// Scripted moving obstacle state (read-only for callers).
typedef struct nspp_mover {
    nspp_mover_def def;
    float length_px;   ///< total polyline length
    float s_px;        ///< arc length of the current position, 0 ... length_px
    float dir;         ///< +1 forwards, -1 backwards
    nspp_vec pos;      ///< current centre
} nspp_mover;

/// One robot's state (read-only for callers; fields below `yields` are bookkeeping):
/// the true pose, and a copy of its agent's state after each step.
typedef struct nspp_robot {
    nspp_robot_def def;        ///< as given (heading/start: initial values)
    nspp_vec pos;              ///< current centre, px
    float heading_rad;         ///< current heading, (-pi, pi]
    nspp_robot_state state;    ///< after the last step
    nspp_path path;            ///< current plan (p[0] ~ pos, p[n-1] = leg goal); n = 0 when none / arrived
    int legs_done;             ///< legs finished
    int legs_total;            ///< 1 or 2 * round_trips
    int sector_waits;          ///< times it stopped for a robot in its sector (events)
    int route_waits;           ///< times it found no route (events)
    int yields;                ///< waiting chains resolved by this robot yielding (events)
    float sector_wait_s;       ///< total time stopped by the sector, s
    float route_wait_s;        ///< total time without a route, s
    nspp_vec leg_start;        ///< where the current leg started
    nspp_vec leg_goal;         ///< where the current leg ends
    nspp_wheels wheels;        ///< last output
    nspp_control_mode mode;    ///< last control branch
    int wait_on;               ///< index of the robot it waits for (sector cause, or the nearest higher
                               ///< robot when it has no route); -1 none
    nspp_status plan_status;   ///< last planner status
    float half_axle_px;        ///< l used by the law and the integrator
    float wait_time_s;         ///< current uninterrupted wait
    float noprog_s;            ///< time since it last got progress_px closer to its goal
    float best_rho;            ///< closest to the leg goal so far, px
    float cycle_time_s;        ///< how long it has been on a wait-for cycle
    float yield_left_s;        ///< > 0 while yielding
    float backoff_s;           ///< time spent backing off in the current yield
    nspp_robot_set yield_set;  ///< lower robots (fleet indices) it plans around while yielding
} nspp_robot;

/// The fleet state, caller-owned (static storage on firmware): about
/// NSPP_MAX_ROBOTS * (sizeof(nspp_agent) + sizeof(nspp_robot)); every agent owns its planner.
typedef struct nspp_fleet {
    nspp_fleet_def def;                          ///< copy of the def (pointers still the caller's)
    int n;                                       ///< robots
    nspp_robot robots[NSPP_MAX_ROBOTS];          ///< in priority order: true poses, agents' states
    int n_movers;
    nspp_mover movers[NSPP_MAX_MOVERS];
    float time_s;                                ///< simulated time, s
    long ticks;                                  ///< steps taken
    long bus_messages;                           ///< messages encoded, decoded and delivered
    nspp_agent_mover observed[NSPP_MAX_MOVERS];  ///< scratch: the movers as every agent sees them
    nspp_agent agents[NSPP_MAX_ROBOTS];          ///< one per robot, in priority order
#if NSPP_PLANNER_FLOOR
    /// floor[i]: the view of agent i's static layer (nspp_planner_floor_view) that the later
    /// agents of its radius plan on (docs/scale.md#shared-static-layer); zero for the others.
    nspp_floor floor[NSPP_MAX_ROBOTS];
#endif
} nspp_fleet;

/// Start a scripted mover at its first point, walking forwards. NSPP_ERR_CAPACITY for more
/// than NSPP_MAX_MOVER_POINTS points; NSPP_ERR_INVALID for no points, a NULL path, a
/// radius <= 0 or a negative or non-finite speed. O(points).
nspp_status nspp_mover_init(nspp_mover *m, const nspp_mover_def *def);

/// Walk a mover dt seconds along its polyline, reflecting at both ends. O(points).
void nspp_mover_advance(nspp_mover *m, float dt);

/// A mover as a robot observes it: its disk and its scripted velocity now. O(points).
nspp_agent_mover nspp_mover_observe(const nspp_mover *m);

/// Paper defaults: planner, control and avoid defaults, arrive 2 px, waypoint 1 px,
/// chains resolved (stall 3 s, cycle 0.5 s, yield 3 s, back-off at most 8 s, progress
/// 4 px), mover lookahead 0.5 s, not strict.
/// map, robots, n_robots, movers, n_movers are NULL / 0: the caller fills them.
nspp_fleet_def nspp_fleet_def_default(void);

/// Set up a fleet: validate, sort robots by priority, place them at their starts, set up
/// one agent per robot (nspp_agent_init: its planner's static layer) and deliver every
/// robot's first message to the others. O(robots * planner init + robots^2).
/// Returns NSPP_OK;
/// NSPP_ERR_INVALID: missing map, duplicate or < 1 priority, radius/speed/heading not
///   finite or <= 0, negative round trips, a start or goal outside the world (closer than
///   its radius to the boundary) or closer than its radius to an obstacle, a mover with
///   no points, a negative speed or radius, an avoid def out of the paper's bounds
///   (h >= 4, Theta >= 30 degrees), bad tolerances, a radius or speed beyond the message's
///   range (msg.h); or the planner's own INVALID;
/// NSPP_ERR_CAPACITY: more than NSPP_MAX_ROBOTS robots, NSPP_MAX_MOVERS movers,
///   NSPP_MAX_MOVER_POINTS points, or the planner's.
/// NSPP_ERR_CONFIG: the caller's nspp_fleet has another size (built with other
///   capacities, types.h).
/// On error *f is unusable. f, def non-NULL.
nspp_status nspp_fleet_init(nspp_fleet *f, const nspp_fleet_def *def, size_t sizeof_fleet);
#define nspp_fleet_init(f, def) nspp_fleet_init((f), (def), NSPP_CONFIG_SIZEOF(nspp_fleet))

/// Feed back the measured pose of robot i (e.g. from physics) before the next step; its
/// agent's pose estimate is set to it (exact localisation).
/// NSPP_ERR_INVALID for i out of range or a non-finite pose. O(1).
nspp_status nspp_fleet_set_pose(nspp_fleet *f, int i, nspp_vec pos, float heading_rad);

/// One tick: movers advance by dt; every robot's message (true pose, last state) goes
/// over the bus; then every agent steps (nspp_agent_step) in priority order: leg
/// bookkeeping (arrival within arrive_tol_px, swap start and goal for round trips),
/// plan in its own view (movers + robots 0 .. i-1, as disks of their own radius;
/// previous plan as view.prev), wheel-speed law towards the first path point farther
/// than waypoint_tol_px, sector avoidance against the lower robots (arrived ones
/// included); then waiting-chain resolution. out[i] for every i < nspp_fleet_count(f).
/// A robot without a route (planner NO_PATH / INVALID) gets zero wheels and replans
/// next tick, except a yielding robot without a detour, which backs off (both wheels
/// -speed/2, only while that keeps its clearance). Poses are not changed: integrate or
/// set_pose afterwards.
/// Returns NSPP_OK; NSPP_ERR_INVALID for dt <= 0 or not finite (nothing changes);
/// NSPP_ERR_CAPACITY when some robot's planner ran out of capacity (that robot waits,
/// all outputs are still written). f, out non-NULL. O(robots * planner).
nspp_status nspp_fleet_step(nspp_fleet *f, float dt, nspp_wheels *out);

/// Unicycle integration (control.h) of every robot's pose by dt with w[i] (each agent's
/// pose estimate follows: nspp_agent_set_pose); no physics, no collision handling. w may be the out array of nspp_fleet_step. O(robots).
void nspp_fleet_integrate(nspp_fleet *f, const nspp_wheels *w, float dt);

/// The agent of robot i (priority order), or NULL when i is out of range. O(1).
const nspp_agent *nspp_fleet_agent(const nspp_fleet *f, int i);

/// Number of robots. O(1).
int nspp_fleet_count(const nspp_fleet *f);

/// Robot i (0-based, priority order: index 0 has the smallest priority number), or NULL
/// when i is out of range. O(1).
const nspp_robot *nspp_fleet_robot(const nspp_fleet *f, int i);

/// Number of moving obstacles. O(1).
int nspp_fleet_mover_count(const nspp_fleet *f);

/// Current disk of mover k (radius 0 at the origin when k is out of range). O(1).
nspp_disk nspp_fleet_mover(const nspp_fleet *f, int k);

/// The disks robot i plans around at the current true poses (movers as their lookahead
/// disks, then robots 0 .. i-1, then lower robots it yields to), for display. Writes at most `max` to disks and
/// returns how many there are (0 for i out of range). O(robots + movers).
int nspp_fleet_view(const nspp_fleet *f, int i, nspp_disk *disks, int max);

/// True when every robot has finished all its legs. O(robots).
bool nspp_fleet_done(const nspp_fleet *f);

#endif /* NSPP_FLEET_H */
