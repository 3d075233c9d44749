/// @file fleet.h
/// All robots, one control tick (DESIGN.md "The fleet step"): for every robot in
/// priority order, plan in its own view, apply the wheel-speed law and sector
/// avoidance, and return wheel speeds. Also scripted moving obstacles, round trips,
/// waiting-chain resolution and a kinematic integrator for tests and firmware-side
/// simulation.
///
/// NOTE: this header is the contract the testbed codes against. The fields and calls
/// below are fixed; the module may add fields and calls.
#ifndef NSPP_FLEET_H
#define NSPP_FLEET_H

#include <nspp/types.h>
#include <nspp/planner.h>
#include <nspp/control.h>
#include <nspp/avoid.h>

/* nspp_wheels (px/s, v = (vr + vl)/2, w = (vr - vl)/(2 l)) lives in control.h. */

/// One robot of a fleet.
typedef struct nspp_robot_def {
    int priority;        ///< path priority, 1 = highest; unique within the fleet
    float radius_px;     ///< body radius L, px (> 0)
    nspp_vec start;      ///< start position, px
    nspp_vec goal;       ///< target position, px
    float heading_rad;   ///< initial heading, rad (0 = +x, counter-clockwise towards +y)
    float speed_px_s;    ///< forward speed k, px/s (> 0)
    int round_trips;     ///< 0: one leg start -> goal; n > 0: n round trips (2n legs, paper §4.1)
} nspp_robot_def;

/// A scripted moving obstacle: a disk walking a polyline back and forth.
typedef struct nspp_mover_def {
    float radius_px;
    const nspp_point *path; ///< caller-owned polyline, 1 ... NSPP_MAX_MOVER_POINTS points
    int n;
    float speed_px_s;       ///< >= 0
} nspp_mover_def;

/// What a robot is doing after a step.
typedef enum nspp_robot_state {
    NSPP_ROBOT_DRIVING = 0,   ///< forward mode (mode 2)
    NSPP_ROBOT_ROTATING,      ///< rotation mode (mode 1)
    NSPP_ROBOT_WAIT_SECTOR,   ///< stopped: a lower-priority robot is in its sector (Eq. 6)
    NSPP_ROBOT_WAIT_ROUTE,    ///< stopped: no route in its view this tick
    NSPP_ROBOT_YIELDING,      ///< resolving a waiting chain
    NSPP_ROBOT_ARRIVED        ///< all legs done
} nspp_robot_state;

/// Name of a robot state ("driving", "rotating", "wait-sector", ...).
const char *nspp_robot_state_str(nspp_robot_state s);


/// Tunables of the fleet; fill with nspp_fleet_def_default() and change fields by name.
/// (The module adds the control and avoidance defs and any further tunables here.)
typedef struct nspp_fleet_def nspp_fleet_def;

/// The fleet state, caller-owned (static storage on firmware). See fleet.c for size.
typedef struct nspp_fleet nspp_fleet;

/// Read-only state of robot `i` (0-based, in priority order: index 0 is priority 1).
typedef struct nspp_robot nspp_robot;

/* Required calls (the testbed depends on these names and meanings):
 *
 * nspp_fleet_def nspp_fleet_def_default(void);
 *     paper defaults; def.map, def.robots, def.n_robots, def.movers, def.n_movers to fill.
 * nspp_status nspp_fleet_init(nspp_fleet *f, const nspp_fleet_def *def);
 *     validates (unique priorities, capacities, starts/goals inside the world and free),
 *     sorts robots by priority, builds the static layers. NSPP_ERR_INVALID / _CAPACITY.
 * nspp_status nspp_fleet_set_pose(nspp_fleet *f, int i, nspp_vec pos, float heading_rad);
 *     feed back the measured pose (e.g. from physics) before the next step.
 * nspp_status nspp_fleet_step(nspp_fleet *f, float dt, nspp_wheels *out);
 *     one tick: movers advance by dt, every robot replans in its view, control law,
 *     sector avoidance, chain resolution; out[i] for i < nspp_fleet_count(f).
 * void nspp_fleet_integrate(nspp_fleet *f, const nspp_wheels *w, float dt);
 *     unicycle integration of every robot's pose by dt (no physics).
 * int nspp_fleet_count(const nspp_fleet *f);
 * const nspp_robot *nspp_fleet_robot(const nspp_fleet *f, int i);
 *     fields: def (nspp_robot_def), pos, heading_rad, state, path (nspp_path, current plan),
 *     legs_done, legs_total, sector_waits, route_waits, yields (counts of ticks/events).
 * int nspp_fleet_mover_count(const nspp_fleet *f);
 * nspp_disk nspp_fleet_mover(const nspp_fleet *f, int k);   current disk of mover k
 * int nspp_fleet_view(const nspp_fleet *f, int i, nspp_disk *disks, int max);
 *     the disks robot i plans around this tick (movers + robots 0..i-1), for display.
 * bool nspp_fleet_done(const nspp_fleet *f);   every robot arrived (all legs)
 */

#endif /* NSPP_FLEET_H */
