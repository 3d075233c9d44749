/* Internal to the sweep module: what its parts share.
 *   sweep.c         tb_sweep_run / tb_sweep_main: plan, jobs, pool, outputs; the tb_run glue
 *   sweep_opts.c    options (--shard, --shard-from-env, --method) and the plan
 *   sweep_config.c  configurations: count, rank <-> order, names, shards, apply
 *   sweep_pool.c    the worker processes
 *   sweep_out.c     runs.csv/jsonl, summaries, plots, best/worst pictures
 *   sweep_read.c    the merge's runs.csv reader
 *   sweep_merge.c   merging shard directories */
#ifndef TB_SWEEP_INT_H
#define TB_SWEEP_INT_H

#include "sweep.h"
#include "tis.h"

/* One run of the sweep: a configuration (by rank) and a method. */
typedef struct tb_sweep_job {
    int64_t rank;
    tb_method m;
} tb_sweep_job;

/* What every part reads: the scenario, the options, the runner and the jobs (a merge
 * has no jobs). */
typedef struct tb_sweep_engine {
    const tb_scenario *sc;
    const tb_sweep_opts *o;
    tb_sweep_runner run;
    void *ctx;
    const tb_sweep_job *jobs;
    long n_jobs;
} tb_sweep_engine;

/* ---- sweep.c */
/* The runner of tb_sweep_main: tb_run with frames off (or into frames_dir). */
int tb_sweep_run_with_tb_run(void *ctx, const tb_scenario *sc, tb_method m, const char *frames,
                             tb_sweep_outcome *out);

/* ---- sweep_opts.c */
/* The output directory: out_dir when given (1 ... TB_SWEEP_OUT_MAX characters), else
 * the default for the scenario's name. Returns 0 or 2 (err: one line). */
int tb_sweep_plan_dir(const tb_scenario *sc, const char *out_dir, char *dir, size_t n, char *err,
                      size_t err_len);

/* ---- sweep_config.c */
/* The name of the configuration of rank `rank` under e's samples and seed. */
void tb_sweep_cfg_name_of(const tb_sweep_engine *e, int64_t rank, char *name);

/* ---- sweep_pool.c */
/* Monotonic clock, s. */
double tb_sweep_now_s(void);
/* Run job j in this process (frames NULL: none); out is always filled. */
void tb_sweep_do_job(const tb_sweep_engine *e, const tb_sweep_job *j, const char *frames, tb_sweep_outcome *out);
/* Run every job of e on `jobs` workers; results[idx]. Returns 0 or -1 (system error). */
int tb_sweep_run_parallel(const tb_sweep_engine *e, int jobs, tb_sweep_outcome *results);

/* ---- sweep_out.c */
/* Round every value of res to what runs.csv keeps of it. */
void tb_sweep_keep_csv_precision(tb_sweep_outcome *res, long n);
/* mkdir -p dir; then it must be a directory. Returns 0, or 3 with one line on stderr. */
int tb_sweep_make_out_dir(const char *dir);
/* Everything after the runs (see sweep_out.c). workers <= 0: a merge of -workers
 * directories. Returns 0 or 3 (cannot write). */
int tb_sweep_finish(const tb_sweep_engine *e, const char *dir, const tb_sweep_outcome *res, long n_jobs,
                    const tb_method *ms, int n_ms, int64_t count, int64_t begin, int64_t end, double elapsed,
                    int workers);

#endif
