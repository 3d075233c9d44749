/// @file agent.h
/// One robot's whole NSPP controller (docs/agent.md): the code that runs on each AGV.
/// It knows its own pose (from localisation, passed in every tick), the other robots
/// only from the messages they broadcast (msg.h; kept in its peer table), and the
/// moving obstacles it observes (disks with a velocity). Every tick it builds its own
/// view (paper §3.1, Fig. 4: movers and every higher-priority peer as disks), replans
/// with its previous path, applies the wheel-speed law (§3.3), the sector and corridor
/// (§3.4), and the waiting-chain rule, and returns wheel speeds. It holds one planner
/// and never reads another robot's state except through messages.
///
/// Firmware loop (one tick of dt seconds):
/// ```c
/// in.time_s = now; in.dt_s = dt; in.pos = loc.pos; in.heading_rad = loc.heading;
/// while (radio_recv(buf, &len)) nspp_agent_receive_bytes(&agent, buf, len, now);
/// nspp_agent_step(&agent, &in, &wheels);
/// nspp_agent_message(&agent, &msg); nspp_msg_encode(&msg, buf, sizeof buf); radio_send(buf);
/// drive(wheels);
/// ```
///
/// What a robot assumes (docs/faults.md): a pose measurement is within pose_error_px of
/// the truth and the estimate it steers by and broadcasts (as every peer's) within
/// pose_est_factor x pose_error_px, its pose estimate is pose_latency_s old, the
/// clocks agree, a peer moves no faster than its broadcast speed or this robot's speed,
/// the peers run the same rules with the same tunables, priorities are unique, and a peer
/// it has never heard from does not exist. A peer's last message is moved on to the
/// present (speed x age) and its disk grown by what it could have moved since plus both
/// pose errors; a peer silent longer than max_msg_age_s is lost: kept as a stopped disk
/// that grows. Within these bounds the safety guard keeps every body clear.
#ifndef NSPP_AGENT_H
#define NSPP_AGENT_H

#include <nspp/types.h>
#include <nspp/map.h>
#include <nspp/msg.h>
#include <nspp/planner.h>
#include <nspp/control.h>
#include <nspp/avoid.h>
#include <nspp/livelock.h>

/// One robot.
typedef struct nspp_robot_def {
    int priority;        ///< path priority, 1 = highest; unique within the fleet (1 ... 65 535)
    float radius_px;     ///< body radius L, px (> 0, <= NSPP_MSG_MAX_RADIUS_PX)
    nspp_vec start;      ///< start position, px
    nspp_vec goal;       ///< target position, px
    float heading_rad;   ///< initial heading, rad (0 = +x, counter-clockwise towards +y)
    float speed_px_s;    ///< forward speed k, px/s (> 0)
    int round_trips;     ///< 0: one leg start -> goal; n > 0: n round trips (2n legs, paper §4.1)
    float half_axle_px;  ///< l of Eq. 3, px; 0 (or less) means l = radius_px
} nspp_robot_def;

/// Where a robot's time goes (nspp_agent.state_s): one bucket per tick it has not
/// arrived. A guard stop (the safety guard, docs/faults.md#guard) reports
/// NSPP_ROBOT_WAIT_SECTOR on the wire but has its own bucket here.
typedef enum nspp_agent_tis {
    NSPP_TIS_DRIVING = 0,   ///< forward mode (NSPP_ROBOT_DRIVING)
    NSPP_TIS_ROTATING,      ///< turning in place (NSPP_ROBOT_ROTATING)
    NSPP_TIS_SECTOR,        ///< stopped by the sector or corridor (NSPP_ROBOT_WAIT_SECTOR)
    NSPP_TIS_ROUTE,         ///< stopped without a route (NSPP_ROBOT_WAIT_ROUTE)
    NSPP_TIS_YIELD,         ///< yielding to break a waiting chain (NSPP_ROBOT_YIELDING)
    NSPP_TIS_GIVE_WAY,      ///< stopped by speed scaling for a higher robot's predicted motion
                            ///< (NSPP_ROBOT_DRIVING on the wire: it still gives way)
    NSPP_TIS_GUARD,         ///< stopped by the safety guard
    NSPP_TIS_ASIDE,         ///< arrived, then away from its goal to let a blocked peer by:
                            ///< leaving, driving aside, parked aside, driving back
                            ///< (docs/agent.md#parked-robots; NSPP_AGENT_PARK_ASIDE)
    NSPP_TIS_COUNT
} nspp_agent_tis;

/// The robot, its tunables and the rules it shares with its peers; fill with
/// nspp_agent_def_default() and change fields by name.
typedef struct nspp_agent_def {
    nspp_robot_def robot;           ///< the robot (required: the caller fills it)
    nspp_planner_def planner;       ///< margin, cell, ...; radius_px is set from robot.radius_px
    nspp_control_def control;       ///< wheel-speed law; half_axle_px is set from the robot
    nspp_avoid_def avoid;           ///< sector avoidance (validated at init)
    float arrive_tol_px;            ///< a leg ends when the centre is this close to its goal (default 2 px)
    float waypoint_tol_px;          ///< path points closer than this are passed over (default 1 px)
    bool resolve_chains;            ///< detect and break waiting chains (default true)
    float stall_s;                  ///< stopped by its sector without progress this long: yield (default 3 s)
    float cycle_s;                  ///< on a wait-for cycle this long: the cycle's rule applies (default 0.5 s)
    float yield_s;                  ///< how long a yield lasts (default 3 s)
    nspp_livelock_def livelock;     ///< repeated yields without progress: longer yields (livelock.h)
    float backoff_max_s;            ///< longest back-off per yield (default 8 s)
    float progress_px;              ///< getting this much closer to the goal counts as progress (default 4 px)
    float mover_lookahead_s;        ///< plan around each mover's sweep over this horizon (default 0.5 s):
                                    ///< one disk at pos + vel * h / 2, radius grown by |vel| * h / 2; 0 = now
    float peer_lookahead_s;         ///< plan around each moving higher peer's disk moved on by its broadcast
                                    ///< speed over this horizon, s (default 0.2 s; 0: its present disk; at
                                    ///< most 2 s; docs/paper.md#peer-lookahead, NSPP_AGENT_HORIZON)
    float follow_deg;               ///< follow a higher peer that drives away ahead on about this robot's
                                    ///< heading (both angles within this, degrees) instead of planning
                                    ///< around it: keep out of its predicted disk by speed (default 60;
                                    ///< 0: off; at most 90; docs/paper.md#follow-higher, NSPP_AGENT_FOLLOW)
    bool steer_near_movers;         ///< keep control.alpha_drive_rad with movers in view (default false:
                                    ///< the paper's forward law there, docs/paper.md#follow-higher; a
                                    ///< fault model that needs steering against wheel errors sets it)
    bool bounded_view;              ///< a windowed planner's view holds only the movers and peers whose
                                    ///< disks reach its plan's window (default true; no effect without a
                                    ///< window or with NSPP_AGENT_RELEVANT_VIEW 0;
                                    ///< docs/scale.md#views-bounded-by-relevance)
    bool park_aside;                ///< an arrived robot that a waiting peer names as its blocker steps
                                    ///< aside and comes back, and a robot without a route names the
                                    ///< parked peer that closes it (default true; false under
                                    ///< paper_strict; no effect with NSPP_AGENT_PARK_ASIDE 0;
                                    ///< docs/agent.md#parked-robots)
#if NSPP_AGENT_FULL_RETRY && NSPP_MAX_WINDOW_SITES > 0
    float full_retry_s;             ///< a windowed plan that fell back to the full diagram and found no
                                    ///< route there: plan only in the window this long before the full
                                    ///< diagram again (default 1 s; 0: every plan, as without the switch;
                                    ///< docs/paper.md#full-diagram-retry, NSPP_AGENT_FULL_RETRY)
#endif
    float pose_error_px;            ///< bound on the error of a pose measurement (own and peers'), px
                                    ///< (default 0)
    float pose_est_factor;          ///< the blended estimate's error bound over pose_error_px, in
                                    ///< [0, 1] (default 0.5, 1 with NSPP_AGENT_EST_BOUND 0): peer disks
                                    ///< grow by twice pose_est_factor x pose_error_px, the guard and
                                    ///< the static margin by once (docs/faults.md#estimate-bound)
    float heading_error_rad;        ///< bound on the heading error, rad (default 0): the mode switch
                                    ///< leaves forward mode only past alpha_switch + 2 x this
    float pose_latency_s;           ///< age of the pose passed in, s (default 0): moved on by the
                                    ///< wheels it sent since (at most NSPP_AGENT_WHEEL_HISTORY ticks)
    float max_msg_age_s;            ///< a peer silent longer than this is lost (default 0.5 s)
    float lost_growth_px;           ///< a lost peer's disk grows at this robot's speed up to this, px
                                    ///< (default 40)
    float guard_gap_px;             ///< safety guard: a tick that would close a gap to below this is
                                    ///< stopped, px (default 0.5; < 0: no guard)
    bool paper_strict;              ///< the paper's rules literally: forces control.paper_strict and
                                    ///< avoid.paper_strict, no chain resolution, no mover lookahead
                                    ///< (docs/paper.md#forward-speed, #no-overshoot, #side-corridor,
                                    ///< #waiting-chains); the planner follows planner.paper_strict
} nspp_agent_def;

/// A moving obstacle as the robot observes it (sensors; in the testbed, the scripts).
typedef struct nspp_agent_mover {
    nspp_vec pos;       ///< centre now, px
    nspp_vec vel;       ///< velocity, px/s (held for the lookahead)
    float radius_px;    ///< > 0
} nspp_agent_mover;

/// What the robot knows this tick besides its peer table.
typedef struct nspp_agent_input {
    float time_s;                       ///< its clock, s (>= 0, not decreasing; stamps its message)
    float dt_s;                         ///< this control tick, s (> 0): the law's no-overshoot limit
    nspp_vec pos;                       ///< own pose estimate: centre, px
    float heading_rad;                  ///< own heading, rad
    const nspp_agent_mover *movers;     ///< observed moving obstacles, may be NULL when n_movers == 0
    int n_movers;                       ///< 0 ... NSPP_MAX_MOVERS
} nspp_agent_input;

/// One peer in the table: its last message and when it arrived.
typedef struct nspp_peer {
    nspp_peer_msg msg;      ///< last accepted message
    float rx_time_s;        ///< receiver's time when it arrived, s
    bool lost;              ///< silent longer than max_msg_age_s (until its next message)
} nspp_peer;

/// Wheel commands kept to move a delayed pose estimate on to the present (16 B each).
#ifndef NSPP_AGENT_WHEEL_HISTORY
#define NSPP_AGENT_WHEEL_HISTORY 8
#endif

/// The peers a robot has heard from. Slots are stable (first message order); `order`
/// lists the slots by ascending priority, the order views and rules visit them in.
typedef struct nspp_peer_table {
    int n;                                  ///< peers, 0 ... NSPP_MAX_ROBOTS
    nspp_peer peers[NSPP_MAX_ROBOTS];       ///< slots 0 .. n-1
    uint16_t order[NSPP_MAX_ROBOTS];        ///< slots by ascending priority
} nspp_peer_table;

/// One robot's controller state, caller-owned (static storage on firmware):
/// sizeof(nspp_planner) plus a few KiB (peer table, path, view). Read-only for callers.
typedef struct nspp_agent {
    nspp_agent_def def;        ///< copy of the def (strict switches applied)
    const nspp_map *map;       ///< static layout, caller-owned
    nspp_vec pos;              ///< pose of the last step (or init), px
    float heading_rad;         ///< (-pi, pi]
    float time_s;              ///< time of the last step
    nspp_robot_state state;    ///< after the last step
    nspp_path path;            ///< current plan (p[0] ~ pos, p[n-1] = leg goal); n = 0 when none / arrived
    int legs_done;             ///< legs finished
    int legs_total;            ///< 1 or 2 * round_trips
    int sector_waits;          ///< times it stopped for a robot in its sector (events)
    int route_waits;           ///< times it found no route (events)
    int yields;                ///< waiting chains resolved by this robot yielding (events)
    float sector_wait_s;       ///< total time stopped by the sector, s
    float route_wait_s;        ///< total time without a route, s
    float state_s[NSPP_TIS_COUNT]; ///< seconds spent in each nspp_agent_tis bucket before arrival
                               ///< (all 0 when NSPP_AGENT_TIME_IN_STATE is 0)
    float speed_scale;         ///< fraction of the law's speed it drove at in the last step (1: full)
    float hold_left_s;         ///< moving priority: > 0 while it keeps the path rule for hold_prio
    int hold_prio;             ///< the lower robot it last found unable to give way; 0 none
    nspp_vec leg_start;        ///< where the current leg started
    nspp_vec leg_goal;         ///< where the current leg ends
    nspp_wheels wheels;        ///< last output
    nspp_control_mode mode;    ///< last control branch
    int waits_for;             ///< priority of the robot it waits for (sector cause, or the nearest
                               ///< higher peer when it has no route); 0 none
    nspp_status plan_status;   ///< last planner status
    float half_axle_px;        ///< l used by the law
    float wait_time_s;         ///< current uninterrupted wait
    float noprog_s;            ///< time since it last got progress_px closer to its goal
    float best_rho;            ///< closest to the leg goal so far, px
    float cycle_time_s;        ///< how long it has been on a wait-for cycle
    float yield_left_s;        ///< > 0 while yielding
#if NSPP_AGENT_FULL_RETRY && NSPP_MAX_WINDOW_SITES > 0
    float full_wait_s;         ///< > 0: planning ticks without the full-diagram fallback left, s
#endif
    nspp_livelock livelock;    ///< live-lock detector (livelock.h); .events counts live-locks
    float backoff_s;           ///< time spent backing off in the current yield
    nspp_robot_set yield_to;   ///< peer slots (lower robots) it plans around while yielding
    bool chains_due;           ///< the chain rule of the last step has not run yet
    uint8_t aside;             ///< parked robots give way: phase (0 none; src/agent/park.c), NSPP_AGENT_PARK_ASIDE
    uint8_t aside_ring;        ///< the spot search's ring
    nspp_vec step_pos;         ///< pose the last step used (the chain rule's progress test)
    float last_dt_s;           ///< dt of the last step
    uint16_t aside_for;        ///< priority of the peer it last stepped aside for (0 none)
    uint16_t asides;           ///< times it left its parking spot to let a blocked peer by (events)
    float aside_t;             ///< parked: > 0 seconds named as a blocker, < 0 seconds nobody did
    nspp_peer_table peers;     ///< what it heard
    int n_movers;              ///< movers of the last step
    nspp_agent_mover movers[NSPP_MAX_MOVERS];
    nspp_disk disks[NSPP_MAX_DISKS];  ///< scratch: the view being planned
    nspp_path scratch_path;           ///< scratch: the plan being made
    nspp_planner planner;             ///< its planner (static layer for its radius)
    int guard_stops;           ///< times the safety guard stopped a tick's motion (events)
    int lost_events;           ///< times a peer went silent past max_msg_age_s
    int mover_escapes;         ///< ticks it drove (or turned, to drive) out of a mover's sweep instead of stopping
    bool guarding;             ///< the guard stopped the last tick
    bool route_yielded;        ///< it yielded without a route and made no progress since (docs/paper.md#route-yield)
    uint16_t aside_cand;       ///< the spot search's next candidate on its ring
    int hist_n;                ///< wheel commands in hist (newest at hist_head - 1)
    int hist_head;
    nspp_wheels hist[NSPP_AGENT_WHEEL_HISTORY];
    nspp_vec est_pos;          ///< own estimate of the last step (measurement blended with dead
    float est_heading_rad;     ///< reckoning when pose_error_px > 0)
    float hist_dt[NSPP_AGENT_WHEEL_HISTORY];
} nspp_agent;

/// Paper defaults: planner, control and avoid defaults, arrive 2 px, waypoint 1 px,
/// chains resolved (stall 3 s, cycle 0.5 s, yield 3 s, back-off at most 8 s, progress
/// 4 px), mover lookahead 0.5 s, exact poses (errors and latency 0), peers lost after
/// 0.5 s, lost disks grow to 40 px, guard gap 0.5 px, not strict. robot is zero: the caller fills it.
nspp_agent_def nspp_agent_def_default(void);

/// Check a def: the robot (priority 1 ... 65 535, radius, speed and heading finite and
/// > 0 where they must be, radius and speed within the message ranges, round trips >= 0,
/// start and goal inside the world and clear of obstacles), the avoid def, the
/// tolerances. Returns NSPP_OK or NSPP_ERR_INVALID. O(obstacle vertices).
nspp_status nspp_agent_def_validate(const nspp_agent_def *def, const nspp_map *map);

/// Set up an agent at its start: validate, build its planner's static layer for its
/// radius. map outlives the agent. Returns NSPP_OK; NSPP_ERR_INVALID (bad def, map, or
/// the planner's INVALID); NSPP_ERR_CAPACITY (obstacles > NSPP_MAX_OBSTACLES or the
/// planner's); NSPP_ERR_RANGE (the planner's); NSPP_ERR_CONFIG (the caller's nspp_agent has
/// another size: built with other capacities, types.h). On error *a is unusable.
/// O(planner init).
nspp_status nspp_agent_init(nspp_agent *a, const nspp_agent_def *def, const nspp_map *map, size_t sizeof_agent);
#define nspp_agent_init(a, def, map) nspp_agent_init((a), (def), (map), NSPP_CONFIG_SIZEOF(nspp_agent))

/// Put a decoded peer message into the table at receiver time now_s (replaces the entry
/// of that priority; an older stamp than the entry's is ignored, NSPP_OK). Returns
/// NSPP_OK; NSPP_ERR_INVALID for its own priority or a non-finite now_s;
/// NSPP_ERR_CAPACITY when the table is full (NSPP_MAX_ROBOTS peers). O(peers).
nspp_status nspp_agent_receive(nspp_agent *a, const nspp_peer_msg *m, float now_s);

/// Decode buf (msg.h) and receive it. NSPP_ERR_INVALID for bytes that do not decode
/// (the table is unchanged), else as nspp_agent_receive. O(NSPP_MSG_BYTES + peers).
nspp_status nspp_agent_receive_bytes(nspp_agent *a, const uint8_t *buf, size_t len, float now_s);

/// The peer of that priority, or NULL. O(peers).
const nspp_peer *nspp_agent_peer(const nspp_agent *a, int priority);

/// Apply the waiting-chain rule (docs/paper.md#waiting-chains) of the last step now, with
/// the peers' broadcasts of that same step in the table (the fleet's ideal bus does this).
/// Without this call nspp_agent_step applies it first thing with what the table holds
/// then. A no-op when it already ran or no step was taken. O(peers * log peers).
void nspp_agent_resolve_chains(nspp_agent *a);

/// One control tick: apply the pending chain rule, take the pose and movers from `in`,
/// leg bookkeeping (arrival within arrive_tol_px, swap start and goal for round trips),
/// plan in its own view (movers, every peer of higher priority, and while yielding the
/// lower peers it yields to; its previous plan as view.prev), the wheel law towards the
/// first path point farther than waypoint_tol_px, the sector and corridor against every
/// lower peer (arrived ones included; a contact guard while yielding). No route: zero
/// wheels, except a yielding robot, which backs off (both wheels -speed/2) while that
/// keeps its clearance. With the fault model (NSPP_AGENT_FAULT_MODEL, docs/faults.md)
/// the pose is first moved on over pose_latency_s and smoothed, silent peers are marked
/// lost, the safety guard stops a tick that would close a gap below guard_gap_px, and a
/// robot in a mover's way moves out of it, turning first when the way out is not ahead or
/// back (NSPP_AGENT_MOVER_TURN, docs/faults.md#mover-escape); with a stated pose error it keeps no sector
/// wait inside a mover's lane and steps into one only if it can cross before the mover
/// comes (NSPP_AGENT_MOVER_LANE, docs/faults.md#mover-lanes). Writes *out (zero wheels on
/// error).
/// Returns NSPP_OK; NSPP_ERR_INVALID for dt <= 0, a non-finite pose or time, a bad mover
/// (nothing changes); NSPP_ERR_CAPACITY for more than NSPP_MAX_MOVERS movers (nothing
/// changes) or when the planner ran out of capacity (the robot waits this tick).
/// a, in, out non-NULL. O(peers + planner).
nspp_status nspp_agent_step(nspp_agent *a, const nspp_agent_input *in, nspp_wheels *out);

/// A localisation update between steps (the next step's input replaces it): the pose
/// and time its message reports. NSPP_ERR_INVALID for a non-finite value (nothing
/// changes). O(1).
nspp_status nspp_agent_set_pose(nspp_agent *a, nspp_vec pos, float heading_rad, float time_s);

/// Its broadcast after the last step: priority, time, pose, wheel velocity, radius,
/// state, waits_for, yield and legs. O(1).
void nspp_agent_message(const nspp_agent *a, nspp_peer_msg *m);

/// The disks it plans around now (movers as their lookahead disks, then the higher
/// peers, then the lower peers it yields to). Writes at most max, returns how many
/// there are. O(peers + movers).
int nspp_agent_view(const nspp_agent *a, nspp_disk *disks, int max);

/// True when all its legs are done and it is parked at its goal (not aside, not on its way
/// back: docs/agent.md#parked-robots). O(1).
bool nspp_agent_done(const nspp_agent *a);

#endif /* NSPP_AGENT_H */
