/* Time in state (docs/testbed.md#time-in-state): where each robot's time goes before it
 * arrives, for the run summary (text and JSON) and the sweep summary per method.
 * NSPP robots report every bucket from their agent (nspp_agent.state_s); baselines
 * only what their wheels show (driving, rotating, stopped): their other buckets are NaN,
 * printed "-" and written null. */
#ifndef TB_TIS_H
#define TB_TIS_H

#include <stdio.h>
#include <nspp/agent.h>

/* Buckets 0 .. NSPP_TIS_COUNT-1 are nspp_agent_tis; the last one is "stopped", every
 * stop (NSPP: sector + route + give way + guard). */
#define TB_TIS_STOPPED NSPP_TIS_COUNT
#define TB_TIS_N (NSPP_TIS_COUNT + 1)

typedef struct tb_result tb_result;
typedef struct tb_sweep_outcome tb_sweep_outcome;

/* Bucket names as the tables and JSON keys spell them. */
const char *tb_tis_name(int k);

/* A baseline robot's tick before arrival: driving when it translates faster than
 * 1 px/s, rotating when its wheels still turn it, else stopped. Unknown buckets NaN. */
void tb_tis_baseline_tick(float *tis_s, float vl, float vr, float dt);
/* Start values of a baseline robot (0 for what it can tell, NaN for the rest). */
void tb_tis_baseline_init(float *tis_s);
/* An NSPP robot's buckets from its agent. */
void tb_tis_from_agent(float *tis_s, const nspp_agent *a);
/* Mean over the run's robots, into mean[TB_TIS_N]. */
void tb_tis_run_mean(const tb_result *r, float *mean);

/* Run summary: one line of the fleet mean (text), per-robot and fleet JSON members. */
void tb_tis_print_run(FILE *f, const tb_result *r);
void tb_tis_json_robot(FILE *f, const float *tis_s);
void tb_tis_json_run(FILE *f, const tb_result *r);

/* Sweep: the run's mean into an outcome; values rounded as tis.csv keeps them. */
void tb_tis_outcome(tb_sweep_outcome *out, const tb_result *r);
void tb_tis_keep_precision(tb_sweep_outcome *res, long n);
/* Mean over the runs of method m, into mean[TB_TIS_N] (NaN where unknown). */
void tb_tis_sweep_mean(const tb_sweep_outcome *res, long n, int m, float *mean);
/* The per-method table (text) and one JSON member ("time_in_state_s":{...}). */
void tb_tis_sweep_print(FILE *f, const tb_sweep_outcome *res, long n, const int *ms, int n_ms);
void tb_tis_sweep_json(FILE *f, const tb_sweep_outcome *res, long n, int m);

/* DIR/tis.csv beside runs.csv (method, rank, the buckets): written by every sweep, read
 * back by --merge so a merged summary has the same time in state. Write: 0 or -1. */
int tb_tis_write_runs(const char *dir, const tb_sweep_outcome *res, long n, int header);
/* Fill the rows' buckets from each DIR/tis.csv (rows without one stay NaN). A missing
 * file is no error (NaN buckets); a malformed line is skipped. */
void tb_tis_read_dirs(const char *const *dirs, int n_dirs, tb_sweep_outcome *res, long n);

#endif
