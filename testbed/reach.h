/* Load-time reachability: a scenario whose static map separates a robot's start from
 * its goal is bad input, not a run that waits for 60 s. docs/events.md#unreachable-at-load */
#ifndef TB_REACH_H
#define TB_REACH_H

#include <stddef.h>
#include "scenario.h"

/* Which part of a robot's task the static map cuts off. */
typedef enum tb_reach_cut {
    TB_REACH_OK = 0,   /* a path exists (or the check could not decide: left to the run) */
    TB_REACH_START,    /* the start lies in a pocket (a closed room, behind a narrow gap) */
    TB_REACH_GOAL,     /* the goal lies in a pocket */
    TB_REACH_LEG       /* start and goal both lie on open floor that a wall separates */
} tb_reach_cut;

/* For every robot of sc, alone on the static map (no other robot, no mover): plan from
 * its start to its goal with the library's planner at the robot's radius and the
 * scenario's nspp margin and cell. When the planner finds no path and the free cells of
 * its static grid confirm that start and goal lie in different connected regions, the
 * scenario is rejected. The end whose free region has less than half the cells of the
 * other end's region is the one cut off (start or goal); otherwise the leg is.
 * Returns 0, or 2 with one line in err: "FILE: $.robots[I].goal: robot P: goal [x, y]
 * is cut off from its start ...". A goal that only other robots block is not checked
 * here (the run reports it). cut (may be NULL) receives the verdict of the first
 * failing robot. O(robots * plan + radii * grid cells). */
int tb_reach_check(const tb_scenario *sc, char *err, size_t err_len, tb_reach_cut *cut);

#endif
