/* libFuzzer target: bytes -> tb_scenario_parse -> nspp_fleet_init (+ one fleet step).
 * Checks: no crash / sanitizer report; return value 0 or 2; on 2 exactly one non-empty
 * message line (no newline, NUL-terminated inside the buffer); on 0 the scenario is
 * handed to the library like the testbed does and every status is a documented one. */
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <nspp/fleet.h>
#include "scenario.h"

static tb_scenario sc;
static nspp_fleet fleet;
static nspp_polygon polys[NSPP_MAX_OBSTACLES];
static nspp_robot_def rdefs[NSPP_MAX_ROBOTS];
static nspp_mover_def mdefs[NSPP_MAX_MOVERS];
static nspp_wheels wheels[NSPP_MAX_ROBOTS];

static void fail(const char *what, const char *detail)
{
    fprintf(stderr, "fuzz oracle: %s: %s\n", what, detail ? detail : "");
    abort();
}

static void check_fleet(void)
{
    nspp_map map;
    nspp_fleet_def def = nspp_fleet_def_default();
    for (int k = 0; k < sc.n_obstacles; k++) {
        polys[k].v = sc.obstacles[k].v;
        polys[k].n = sc.obstacles[k].n;
    }
    map.bounds = (nspp_rect){0, 0, sc.width_px, sc.height_px};
    map.shape = sc.circle ? NSPP_WORLD_CIRCLE : NSPP_WORLD_RECT;
    map.obstacles = polys;
    map.n_obstacles = sc.n_obstacles;
    for (int i = 0; i < sc.n_robots; i++) {
        const tb_robot_spec *r = &sc.robots[i];
        memset(&rdefs[i], 0, sizeof rdefs[i]);
        rdefs[i].priority = r->priority;
        rdefs[i].radius_px = r->radius_px;
        rdefs[i].start = r->start;
        rdefs[i].goal = r->goal;
        rdefs[i].heading_rad = r->heading_deg * NSPP_PI / 180.0f;
        rdefs[i].speed_px_s = r->speed_px_s;
        rdefs[i].round_trips = r->round_trips;
    }
    for (int k = 0; k < sc.n_movers; k++) {
        memset(&mdefs[k], 0, sizeof mdefs[k]);
        mdefs[k].radius_px = sc.movers[k].radius_px;
        mdefs[k].path = sc.movers[k].path;
        mdefs[k].n = sc.movers[k].n;
        mdefs[k].speed_px_s = sc.movers[k].speed_px_s;
    }
    def.map = &map;
    def.robots = rdefs;
    def.n_robots = sc.n_robots;
    def.movers = mdefs;
    def.n_movers = sc.n_movers;
    if (sc.nspp.set.margin)
        def.planner.margin_px = sc.nspp.margin_px;
    if (sc.nspp.set.cell)
        def.planner.cell_px = sc.nspp.cell_px;
    if (sc.nspp.set.sector_h)
        def.avoid.sector_h = sc.nspp.sector_h;
    if (sc.nspp.set.sector_deg)
        def.avoid.sector_deg = sc.nspp.sector_deg;
    if (sc.nspp.set.paper_strict) {
        def.paper_strict = sc.nspp.paper_strict != 0;
        def.planner.paper_strict = sc.nspp.paper_strict != 0;
    }
    nspp_status st = nspp_fleet_init(&fleet, &def);
    if (st != NSPP_OK && st != NSPP_ERR_INVALID && st != NSPP_ERR_CAPACITY && st != NSPP_ERR_RANGE)
        fail("nspp_fleet_init returned an undocumented status", nspp_status_str(st));
    if (st != NSPP_OK)
        return;
    if (nspp_fleet_count(&fleet) != sc.n_robots)
        fail("fleet robot count differs from the scenario", sc.name);
    st = nspp_fleet_step(&fleet, sc.tick_s, wheels);
    if (st != NSPP_OK && st != NSPP_ERR_INVALID && st != NSPP_ERR_CAPACITY)
        fail("nspp_fleet_step returned an undocumented status", nspp_status_str(st));
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char err[TB_ERR_MAX];
    memset(err, 'x', sizeof err); /* a missing terminator shows up below */
    const int r = tb_scenario_parse((const char *)data, size, "fuzz.json", &sc, err, sizeof err);
    if (r == 2) {
        const char *nul = memchr(err, '\0', sizeof err);
        if (!nul)
            fail("error message not NUL-terminated", NULL);
        if (err[0] == '\0')
            fail("empty error message", NULL);
        if (strchr(err, '\n') || strchr(err, '\r'))
            fail("error message has more than one line", err);
        return 0;
    }
    if (r != 0) {
        char b[32];
        snprintf(b, sizeof b, "%d", r);
        fail("tb_scenario_parse returned neither 0 nor 2", b);
    }
    check_fleet();
    return 0;
}
