/* A run's summary: the table a person reads and the same as JSON (see run.h). */
#include "run.h"
#include "tis.h"

#include <math.h>
#include <string.h>

/* A clearance, or "-" when there was nothing to measure (one robot: no pair). */
static const char *fmt_px(char *buf, size_t n, float v)
{
    if (!isfinite(v))
        snprintf(buf, n, "-");
    else
        snprintf(buf, n, "%.1f px", v);
    return buf;
}

static void json_num(FILE *f, float v)
{
    if (isfinite(v))
        fprintf(f, "%.3f", v);
    else
        fputs("null", f);
}

static const char *fmt_time(char *buf, size_t n, float t)
{
    if (t < 0.0f)
        snprintf(buf, n, "-");
    else
        snprintf(buf, n, "%.2f", t);
    return buf;
}

void tb_result_print(FILE *out, const tb_scenario *sc, const tb_result *r)
{
    fprintf(out, "%s: %d robots, %d obstacles, %d moving, %s world %d x %d px, tick %.3f s\n", r->name, r->n,
            sc->n_obstacles, sc->n_movers, sc->circle ? "circular" : "rectangular", sc->width_px, sc->height_px,
            sc->tick_s);
    fprintf(out, "method: %s\n", tb_method_label(r->method));
    fprintf(out, "faults: %s%s\n\n", r->faults,
            strcmp(r->faults, "none") && r->method != TB_METHOD_NSPP ? " (not applied: nspp only)" : "");
    fprintf(out, "robot  length_px  arrival_s  trips  legs   sector_waits  route_waits  yields\n");
    for (int i = 0; i < r->n; i++) {
        const tb_robot_result *b = &r->robots[i];
        char at[32], trips[32];
        if (b->round_trips > 0)
            snprintf(trips, sizeof trips, "%d/%d", b->legs_done / 2, b->round_trips);
        else
            snprintf(trips, sizeof trips, "-");
        /* Waits and yields are the fleet's: a baseline has none to count ("-"). */
        char sw[16] = "-", rw[16] = "-", yl[16] = "-";
        if (r->method == TB_METHOD_NSPP) {
            snprintf(sw, sizeof sw, "%d", b->sector_waits);
            snprintf(rw, sizeof rw, "%d", b->route_waits);
            snprintf(yl, sizeof yl, "%d", b->yields);
        }
        fprintf(out, "%5d  %9.1f  %9s  %5s  %2d/%-2d  %12s  %11s  %6s\n", b->priority, b->length_px,
                fmt_time(at, sizeof at, b->arrival_s), trips, b->legs_done, b->legs_total, sw, rw, yl);
    }
    fprintf(out, "\nfleet: ATL %.1f px  MTL %.1f px  makespan %.2f s  arrived %d/%d\n", r->atl_px, r->mtl_px,
            r->makespan_s, r->arrived, r->n);
    fprintf(out, "collisions: robot-robot %d  robot-obstacle %d (boundary %d, moving %d)\n", r->collisions.robot_robot,
            r->collisions.robot_obstacle, r->collisions.robot_wall, r->collisions.robot_mover);
    char rr_s[32], ro_s[32];
    fprintf(out, "min clearance: robot-robot %s  robot-obstacle %s\n", fmt_px(rr_s, sizeof rr_s, r->min_clear_rr_px),
            fmt_px(ro_s, sizeof ro_s, r->min_clear_ro_px));
    if (r->method == TB_METHOD_NSPP) {
        float worst = -1.0f;
        int guards = 0, lost = 0;
        for (int i = 0; i < r->n; i++) {
            worst = fmaxf(worst, r->robots[i].arrive_err_px);
            guards += r->robots[i].guard_stops;
            lost += r->robots[i].lost_events;
        }
        fprintf(out, "robustness: guard stops");
        for (int i = 0; i < r->n; i++)
            fprintf(out, " %d", r->robots[i].guard_stops);
        fprintf(out, " (total %d); lost peers %d; declared-vs-true arrival at most ", guards, lost);
        if (worst >= 0.0f)
            fprintf(out, "%.1f px", worst);
        else
            fprintf(out, "-");
        if (r->stalled_robots)
            fprintf(out, "; stalled robots %d", r->stalled_robots);
        if (r->est_err_px > 0.0f)
            fprintf(out, "; pose estimate off by at most %.1f px", r->est_err_px);
        fputc('\n', out);
    }
    int waited = 0;
    for (int i = 0; i < r->n; i++)
        waited |= r->robots[i].longest_wait_s > 0.0f;
    if (waited) {
        fprintf(out, "longest wait:");
        for (int i = 0; i < r->n; i++) {
            const tb_robot_result *b = &r->robots[i];
            if (b->longest_wait_s <= 0.0f)
                fprintf(out, "%s %d -", i ? "," : "", b->priority);
            else if (b->longest_wait_on > 0)
                fprintf(out, "%s %d %.2f s %s (robot %d)", i ? "," : "", b->priority, b->longest_wait_s,
                        b->longest_wait_cause, b->longest_wait_on);
            else
                fprintf(out, "%s %d %.2f s %s", i ? "," : "", b->priority, b->longest_wait_s, b->longest_wait_cause);
        }
        fputc('\n', out);
    }
    tb_tis_print_run(out, r);
    if (r->n_plans > 0)
        fprintf(out, "planner: %ld plans, %.3f ms mean, %.3f ms p99, %.3f ms max per plan; fleet step %.3f ms mean\n",
                r->n_plans, r->plan_mean_ms, r->plan_p99_ms, r->plan_max_ms, r->step_mean_ms);
    else
        fprintf(out, "controller: %.3f ms mean per tick\n", r->step_mean_ms);
    if (r->capacity_warnings)
        fprintf(out, "warning: %d fleet steps hit a planner capacity (NSPP_ERR_CAPACITY%s%s)\n", r->capacity_warnings,
                r->capacity_detail[0] ? ": " : "", r->capacity_detail);
    fprintf(out, "run: %d of %d ticks, %.2f s simulated, %.2f s wall, %d frames%s\n", r->steps, r->steps_max,
            r->time_s, r->wall_s, r->frames, r->stalled ? "; stopped early: nothing moved for 60 s" : "");
    const int coll = r->collisions.robot_robot + r->collisions.robot_obstacle;
    if (r->ok) {
        fprintf(out, "result: OK: every robot arrived (all trips)%s, no collision\n",
                r->stalled_robots ? " but the stalled ones" : "");
        return;
    }
    fprintf(out, "result: FAILED: %d/%d robots arrived, %d collisions%s%s\n", r->arrived, r->n, coll,
            r->error[0] ? "; " : "", r->error);
    /* What each robot that did not arrive was doing last, and for how long. */
    for (int i = 0; i < r->n; i++) {
        const tb_robot_result *b = &r->robots[i];
        if (b->arrival_s >= 0.0f)
            continue;
        /* Every leg done and still not in: aside, letting a peer by (docs/agent.md#parked-robots). */
        if (b->legs_done >= b->legs_total)
            fprintf(out, "robot %d did not arrive (aside, %d of %d legs done): %s for the last %.2f s, at [%.0f, %.0f]\n",
                    b->priority, b->legs_done, b->legs_total, b->doing[0] ? b->doing : "aside", b->doing_s,
                    b->end_pos.x, b->end_pos.y);
        else
            fprintf(out, "robot %d did not arrive (leg %d of %d): %s for the last %.2f s, at [%.0f, %.0f]\n",
                    b->priority, b->legs_done + 1, b->legs_total, b->doing[0] ? b->doing : "driving", b->doing_s,
                    b->end_pos.x, b->end_pos.y);
    }
}

/* A JSON string literal (quotes, backslashes and control characters escaped). */
static void json_str(FILE *f, const char *s)
{
    fputc('"', f);
    for (; *s; s++) {
        const unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            fprintf(f, "\\%c", c);
        else if (c < 0x20)
            fprintf(f, "\\u%04x", c);
        else
            fputc(c, f);
    }
    fputc('"', f);
}

int tb_result_write_json(const char *path, const tb_scenario *sc, const tb_result *r)
{
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    fprintf(f, "{\n  \"scenario\": ");
    json_str(f, r->name);
    fprintf(f, ",\n  \"file\": ");
    json_str(f, sc->file);
    fprintf(f, ",\n  \"method\": \"%s\",\n", tb_method_name(r->method));
    fprintf(f, "  \"ok\": %s,\n  \"faults\": ", r->ok ? "true" : "false");
    json_str(f, r->faults);
    fprintf(f, ",\n  \"robots\": [\n");
    for (int i = 0; i < r->n; i++) {
        const tb_robot_result *b = &r->robots[i];
        char at[32];
        if (b->arrival_s < 0.0f)
            snprintf(at, sizeof at, "null");
        else
            snprintf(at, sizeof at, "%.3f", b->arrival_s);
        fprintf(f,
                "    {\"priority\": %d, \"length_px\": %.3f, \"arrival_s\": %s, \"legs_done\": %d, "
                "\"legs_total\": %d, \"round_trips\": %d, ",
                b->priority, b->length_px, at, b->legs_done, b->legs_total, b->round_trips);
        if (r->method == TB_METHOD_NSPP)
            fprintf(f, "\"sector_waits\": %d, \"route_waits\": %d, \"yields\": %d, \"sector_wait_s\": %.3f, "
                       "\"route_wait_s\": %.3f, \"leg_len_px\": [",
                    b->sector_waits, b->route_waits, b->yields, b->sector_wait_s, b->route_wait_s);
        else /* a baseline has no fleet waits or yields */
            fprintf(f, "\"sector_waits\": null, \"route_waits\": null, \"yields\": null, \"sector_wait_s\": null, "
                       "\"route_wait_s\": null, \"leg_len_px\": [");
        for (int k = 0; k < b->n_legs; k++)
            fprintf(f, "%s%.3f", k ? ", " : "", b->leg_len_px[k]);
        if (r->method == TB_METHOD_NSPP)
            fprintf(f, "], \"longest_wait_s\": %.3f, \"longest_wait_cause\": ", b->longest_wait_s);
        else
            fputs("], \"longest_wait_s\": null, \"longest_wait_cause\": ", f);
        if (b->longest_wait_s > 0.0f)
            json_str(f, b->longest_wait_cause);
        else
            fputs("null", f);
        if (b->longest_wait_on > 0)
            fprintf(f, ", \"longest_wait_on\": %d", b->longest_wait_on);
        else
            fputs(", \"longest_wait_on\": null", f);
        if (r->method == TB_METHOD_NSPP) {
            fprintf(f, ", \"guard_stops\": %d, \"lost_peers\": %d, \"stalled\": %s, \"arrive_error_px\": ",
                    b->guard_stops, b->lost_events, b->stalled ? "true" : "false");
            if (b->arrive_err_px >= 0.0f)
                fprintf(f, "%.3f", b->arrive_err_px);
            else
                fputs("null", f);
        }
        fputs(", \"last_doing\": ", f);
        if (b->arrival_s < 0.0f) {
            json_str(f, b->doing[0] ? b->doing : "driving");
            fprintf(f, ", \"last_doing_s\": %.3f", b->doing_s);
        } else {
            fputs("null, \"last_doing_s\": null", f);
        }
        tb_tis_json_robot(f, b->tis_s);
        fprintf(f, "}%s\n", i + 1 < r->n ? "," : "");
    }
    fprintf(f, "  ],\n  \"arrived\": %d,\n  \"atl_px\": %.3f,\n  \"mtl_px\": %.3f,\n  \"makespan_s\": %.3f,\n",
            r->arrived, r->atl_px, r->mtl_px, r->makespan_s);
    fprintf(f, "  \"collisions\": {\"robot_robot\": %d, \"robot_obstacle\": %d, \"robot_boundary\": %d, "
               "\"robot_moving\": %d},\n",
            r->collisions.robot_robot, r->collisions.robot_obstacle, r->collisions.robot_wall,
            r->collisions.robot_mover);
    fprintf(f, "  \"min_clearance_px\": {\"robot_robot\": ");
    json_num(f, r->min_clear_rr_px);
    fprintf(f, ", \"robot_obstacle\": ");
    json_num(f, r->min_clear_ro_px);
    fprintf(f, "},\n");
    if (r->n_plans > 0)
        fprintf(f, "  \"planner\": {\"plans\": %ld, \"mean_ms\": %.4f, \"p99_ms\": %.4f, \"max_ms\": %.4f, "
                   "\"fleet_step_mean_ms\": %.4f},\n",
                r->n_plans, r->plan_mean_ms, r->plan_p99_ms, r->plan_max_ms, r->step_mean_ms);
    else /* nothing planned (a baseline): no plan times to give */
        fprintf(f, "  \"planner\": {\"plans\": 0, \"mean_ms\": null, \"p99_ms\": null, \"max_ms\": null, "
                   "\"fleet_step_mean_ms\": %.4f},\n",
                r->step_mean_ms);
    tb_tis_json_run(f, r);
    fprintf(f, "  \"stalled\": %s,\n  \"events\": %ld,\n  \"anim_frames\": %d,\n", r->stalled ? "true" : "false",
            r->events, r->anim_frames);
    fprintf(f, "  \"steps\": %d,\n  \"steps_max\": %d,\n  \"time_s\": %.3f,\n  \"wall_s\": %.3f,\n  \"frames\": %d\n}\n",
            r->steps, r->steps_max, r->time_s, r->wall_s, r->frames);
    return fclose(f) == 0 ? 0 : -1;
}
