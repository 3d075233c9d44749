/* Circle-benchmark sweeps (see sweep.h): the plan, the jobs on the worker pool, the
 * outputs; and the run every job performs, tb_run with frames off. The parts:
 * sweep_opts.c (options and plan), sweep_config.c (configurations), sweep_pool.c
 * (worker processes), sweep_out.c (outputs), sweep_read.c and sweep_merge.c (merge). */
#include "sweep_int.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "run.h"
#include "scenario.h"

int tb_sweep_run(const tb_scenario *sc, const tb_sweep_opts *o, tb_sweep_runner run, void *ctx)
{
    char err[TB_SWEEP_OUT_MAX + 256];
    tb_sweep_plan *plan = malloc(sizeof *plan);
    if (!plan) {
        fprintf(stderr, "sweep: out of memory\n");
        return 3;
    }
    if (tb_sweep_plan_make(sc, o, plan, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        free(plan);
        return 2;
    }
    const tb_method *ms = plan->ms;
    const int n_ms = plan->n_ms;
    const int64_t count = plan->count, begin = plan->begin, end = plan->end;
    const long n_jobs = plan->n_runs;
    const char *dir = plan->dir;

    tb_sweep_job *jobs = calloc((size_t)(n_jobs > 0 ? n_jobs : 1), sizeof *jobs);
    tb_sweep_outcome *res = calloc((size_t)(n_jobs > 0 ? n_jobs : 1), sizeof *res);
    if (!jobs || !res) {
        fprintf(stderr, "sweep: out of memory for %ld runs\n", n_jobs);
        free(jobs);
        free(res);
        free(plan);
        return 3;
    }
    /* Only now, with every argument checked: the output directory. */
    if (tb_sweep_make_out_dir(dir) != 0) {
        free(jobs);
        free(res);
        free(plan);
        return 3;
    }
    long at = 0;
    for (int64_t r = begin; r < end; r++) /* rank-major: shards concatenate */
        for (int k = 0; k < n_ms; k++) {
            jobs[at].rank = r;
            jobs[at].m = ms[k];
            at++;
        }
    tb_sweep_engine e = {sc, o, run, ctx, jobs, n_jobs};
    int workers = o->jobs > 0 ? o->jobs : (int)sysconf(_SC_NPROCESSORS_ONLN);
    double t0 = tb_sweep_now_s();
    int rc = tb_sweep_run_parallel(&e, workers, res);
    double elapsed = tb_sweep_now_s() - t0;
    if (rc != 0) {
        fprintf(stderr, "sweep: cannot start worker processes: %s\n", strerror(errno));
        free(jobs);
        free(res);
        free(plan);
        return 3;
    }
    tb_sweep_keep_csv_precision(res, n_jobs);
    tb_tis_keep_precision(res, n_jobs);
    int out_rc = tb_sweep_finish(&e, dir, res, n_jobs, ms, n_ms, count, begin, end, elapsed, workers);
    free(jobs);
    free(res);
    free(plan);
    return out_rc;
}

/* ---------------------------------------------------------------- tb_run glue */
/* tb_run with frames off (or into frames_dir for the best/worst pictures). Runs that
 * ran but did not finish or collided (tb_run 1) are outcomes with status 0: the
 * arrivals and collisions say how they went. Rejected runs keep tb_run's status. */
int tb_sweep_run_with_tb_run(void *ctx, const tb_scenario *sc, tb_method m, const char *frames,
                           tb_sweep_outcome *out)
{
    (void)ctx;
    tb_run_opts ro = tb_run_opts_default();
    ro.frames_dir = frames;
    ro.method = (int)m;
    ro.quiet = 1;
    if (frames)
        ro.every = 25;
    tb_result *r = calloc(1, sizeof *r);
    if (!r)
        return -ENOMEM;
    int rc = tb_run(sc, &ro, r);
    if (rc == 0 || rc == 1) {
        out->status = 0;
        out->n = r->n;
        for (int i = 0; i < r->n && i < NSPP_MAX_ROBOTS; i++) {
            int pr = r->robots[i].priority;
            if (pr >= 1 && pr <= NSPP_MAX_ROBOTS)
                out->len_px[pr - 1] = r->robots[i].length_px;
        }
        out->atl_px = r->atl_px;
        out->mtl_px = r->mtl_px;
        out->makespan_s = r->makespan_s;
        out->arrived = r->arrived;
        out->robot_robot = r->collisions.robot_robot;
        out->robot_obstacle = r->collisions.robot_obstacle;
        out->min_clearance_px = r->min_clear_rr_px;
        out->steps = r->steps;
        tb_tis_outcome(out, r);
    } else {
        out->status = rc;
        out->atl_px = out->mtl_px = NAN;
    }
    free(r);
    return out->status;
}

int tb_sweep_main(const tb_scenario *sc, const tb_sweep_opts *o)
{
    return tb_sweep_run(sc, o, tb_sweep_run_with_tb_run, NULL);
}
