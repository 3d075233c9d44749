/* Scenario files (maps/NAME.json, schema in maps/schema.json): loading and validation.
 * Every error is one line "FILE: $.json.path: problem" (syntax errors:
 * "FILE:LINE:COL: ..."), and the loader returns 2, the testbed's bad-input exit code. */
#ifndef TB_SCENARIO_H
#define TB_SCENARIO_H

#include <stddef.h>
#include <nspp/types.h>
#include "baselines.h"
#include "faults.h"

#define TB_NAME_MAX 64
#define TB_ERR_MAX 512
/* Largest world side, px: keeps every coordinate far inside the exact-predicate range. */
#define TB_WORLD_MAX_PX 100000
/* Scenario defaults (the paper's values). */
#define TB_DEFAULT_TICK_S 0.038f
#define TB_DEFAULT_STEPS 20000
#define TB_DEFAULT_SPEED_PX_S 100.0f
#define TB_DEFAULT_MARGIN_PX 2.0f
#define TB_DEFAULT_SECTOR_H 4.5f
#define TB_DEFAULT_SECTOR_DEG 45.0f

typedef struct tb_robot_spec {
    int priority;        /* 1 = highest, unique */
    float radius_px;
    nspp_vec start, goal;
    float heading_deg;   /* 0 = +x, 90 = +y (down the picture) */
    float speed_px_s;
    int round_trips;     /* 0: one leg; n: n round trips (2n legs) */
} tb_robot_spec;

typedef struct tb_obstacle_spec {
    int n;
    nspp_point v[NSPP_MAX_POLY_VERTICES];
} tb_obstacle_spec;

typedef struct tb_mover_spec {
    float radius_px;
    int n;
    nspp_point path[NSPP_MAX_MOVER_POINTS];
    float speed_px_s;
} tb_mover_spec;

/* The "nspp" section: planner and avoidance tunables (fields absent from the file keep
 * the library defaults; `set` says which were given). */
typedef struct tb_nspp_spec {
    float margin_px;
    int cell_px;
    float sector_h;
    float sector_deg;
    int paper_strict; /* extension: 1 = the paper's literal rules (docs/paper.md#where-nspp-departs-from-the-paper) */
    float edge_spacing_px;     /* extra corners on obstacle edges (0: the planner's 1 diameter) */
    float boundary_spacing_px; /* extra corners on the boundary (0: the planner's 2 diameters) */
    float window_px;           /* extension: nspp_planner_def.window_px (docs/scale.md); 0 = the full diagram */
    float site_offset_px;      /* extension: nspp_planner_def.site_offset_px (docs/paper.md#site-offset); 0 = the outline */
    int priority_mode;         /* extension: nspp_priority_mode, "path" 0 / "moving" 1 (docs/paper.md#moving-priority) */
    float steer_rad;           /* extension: nspp_control_def.alpha_drive_rad (docs/paper.md#steer-while-driving) */
    float steer_gain;          /* extension: nspp_control_def.tick_gain, (0, 1] */
    int narrow_gaps;           /* extension: nspp_planner_def.narrow_gaps (docs/paper.md#narrow-gaps) */
    float peer_lookahead_s;    /* extension: nspp_agent_def.peer_lookahead_s, [0, 2] (docs/paper.md#peer-lookahead) */
    float follow_deg;          /* extension: nspp_agent_def.follow_deg, [0, 90] (docs/paper.md#follow-higher) */
    int park_aside;            /* extension: nspp_agent_def.park_aside (docs/agent.md#parked-robots) */
    struct {
        int margin, cell, sector_h, sector_deg, paper_strict, edge_spacing, boundary_spacing, window, priority_mode;
        int steer, steer_gain, narrow_gaps, peer_lookahead, site_offset, follow, park_aside;
    } set;
} tb_nspp_spec;

/* A floor imported from a ROS map ("world": {"ros_map": ...}, testbed/rosmap.h). */
typedef struct tb_import_info {
    int ros;              /* 1: the world came from a ROS map */
    char map[256];        /* the YAML file */
    float px_per_m;
    int polygons;         /* obstacles made from the map (after the file's own) */
    int specks, speck_cells, filled, cuts;
    int spacing_auto;     /* 1: nspp.edge_spacing chosen by the importer */
    int gvd_plans, gvd_failed, static_sites; /* the connectivity check of that choice */
} tb_import_info;

typedef struct tb_scenario {
    char name[TB_NAME_MAX];
    char file[256];
    int width_px, height_px;
    int circle;          /* world.shape == "circle" */
    float tick_s;
    int steps;
    int n_robots;
    tb_robot_spec robots[NSPP_MAX_ROBOTS];
    int n_obstacles;
    tb_obstacle_spec obstacles[NSPP_MAX_OBSTACLES];
    int n_movers;
    tb_mover_spec movers[NSPP_MAX_MOVERS];
    tb_nspp_spec nspp;
    tb_method method;
    tb_import_info import;
    tb_faults faults;    /* "faults" (docs/faults.md); all zero: none */
} tb_scenario;

/* Parse and validate `len` bytes of JSON (`file` only names it in messages).
 * Returns 0, or 2 with one line (no newline) in err. sc is complete only on 0. */
int tb_scenario_parse(const char *text, size_t len, const char *file, tb_scenario *sc,
                      char *err, size_t err_len);

/* Read `file` and tb_scenario_parse it. Returns 0 or 2 (unreadable file included). */
int tb_scenario_load(const char *file, tb_scenario *sc, char *err, size_t err_len);

/* Re-run the semantic checks after a caller changed fields (e.g. --steps, an
 * override in a test). Returns 0 or 2 with the message in err. */
int tb_scenario_check(tb_scenario *sc, char *err, size_t err_len);

#endif
