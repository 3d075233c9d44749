/* Circle-benchmark sweeps (paper §4.2, Figures 13-16): run every configuration of a
 * circle scenario (robot 1 fixed at P1) or a seeded sample of them, for one or more
 * methods, in parallel worker processes; write per-run CSV and JSON lines, a summary
 * per method (ATL, MTL, makespan, collisions, failures, best and worst configuration),
 * trajectory pictures of the best and worst runs and two plots.
 *
 * Positions. P1..Pn are the robots of the scenario file *in file order*: P_p is the
 * start, goal and heading of the p-th robot entry. A configuration c[0..n-1] lists the
 * robot numbers (priorities) at P1..Pn: "1432" puts robot 1 at P1, robot 4 at P2 ...
 * (for four robots on maps/circle4.json P1..P4 are the paper's P1, P3, P5, P7). Every
 * robot keeps its own radius, speed and round trips and takes the start, goal and
 * heading of its position.
 *
 * Order. Configurations are numbered 0 .. count-1: with every configuration, rank k is
 * the k-th permutation of robots 2..n in lexicographic order (rank 0 = "123...n");
 * with --samples S, rank k is drawn from the seed and k alone (without repeats while
 * the full list is small enough to index, i.e. n <= 20). Each rank is independent of
 * the others, so a shard I/N is the ranks k with k * N / count == I - 1 (contiguous), and
 * shard outputs concatenated in I order equal the unsharded output. */
#ifndef TB_SWEEP_H
#define TB_SWEEP_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <nspp/config.h>
#include <nspp/agent.h>
#include "baselines.h"

typedef struct tb_scenario tb_scenario;

/* Longest configuration name: robot numbers of up to two digits joined by '-' when
 * n > 9 ("1-12-5-..."), plain digits otherwise ("1432"). */
#define TB_SWEEP_NAME_MAX (3 * NSPP_MAX_ROBOTS + 1)

/* Most robots whose configurations a sweep lists in full: 15 robots have 14! = 8.7e10,
 * 16 robots 15! = 1.3e12. From TB_SWEEP_ENUM_MAX_ROBOTS + 1 robots on, --samples is
 * required (exit 2 without it). */
#define TB_SWEEP_ENUM_MAX_ROBOTS 15
/* Most runs (configurations x methods) in one sweep or shard, and rows in one merge: the
 * job and result tables cost about 200 bytes a run (0.8 GiB at the limit). More is an
 * exit 2 that names the limit, never a truncated allocation. */
#define TB_SWEEP_MAX_RUNS (1L << 22)
/* Longest --out directory, in characters: every file the sweep writes (frames of the
 * best and worst runs included) is that directory plus at most 130 characters, which
 * must fit the 1 100-byte path buffers of the run loop. Longer is an exit 2. */
#define TB_SWEEP_OUT_MAX 900
/* Largest trajectory length (and so ATL and MTL) the merge reads, px: a body moves at
 * most 200 px a tick (the loader's limit) for at most 1e8 ticks, 2e10 px. Larger values
 * are no sweep's output, and would overflow the plots' scales. */
#define TB_SWEEP_LEN_MAX_PX 1e11
/* Longest runs.csv line the merge reads (32 robots need about 500 bytes). */
#define TB_SWEEP_LINE_MAX 4096

typedef struct tb_sweep_opts {
    unsigned methods;      /* bit (1u << tb_method) per method to run; 0 = the scenario's method */
    int jobs;              /* worker processes; <= 0: the number of online cores */
    int shard_index;       /* 1-based I of --shard I/N */
    int shard_count;       /* N of --shard I/N; 1 = no sharding */
    long samples;          /* 0: every configuration; > 0: this many seeded samples */
    uint64_t seed;         /* sample seed (default 2021) */
    const char *out_dir;   /* created if missing (at most TB_SWEEP_OUT_MAX characters);
                              NULL: "build/sweep/" + the scenario name sanitised
                              (tb_sweep_default_dir) */
    bool pictures;         /* rerun best and worst per method with frames (default true) */
    bool quiet;            /* no summary table on stdout */
    int steps;             /* > 0: override the scenario's step limit per run */
} tb_sweep_opts;

tb_sweep_opts tb_sweep_opts_default(void);

/* Parse "I/N" (1 <= I <= N). Returns 0 or -1. */
int tb_sweep_parse_shard(const char *s, int *index, int *count);
/* `--shard-from-env`: I/N of this process from its scheduler's environment.
 * A Slurm job array (SLURM_ARRAY_TASK_ID, _COUNT, _MIN, and _MAX when set): I =
 * TASK_ID - TASK_MIN + 1, N = TASK_COUNT, so --array=0-3 and --array=1-4 both give
 * shards 1/4 .. 4/4; the array must be one contiguous range (no step, no list with
 * gaps). Otherwise NSPP_SHARD=I/N (any other scheduler, GNU parallel, a rerun of one
 * shard as a plain job). Both set: they must agree. Returns 0, or -1 with one line
 * (which variable, what was expected) in err when the variables are absent,
 * malformed or inconsistent. */
int tb_sweep_shard_from_env(int *index, int *count, char *err, size_t err_size);
/* Parse "all" or a comma list of method names ("nspp,orca") into a bit mask. 0 or -1. */
int tb_sweep_parse_methods(const char *s, unsigned *mask);

/* Entry point for `testbed MAP --sweep [...]`. Runs the sweep described by o on the
 * scenario sc (not modified), prints the summary table on stdout and progress on stderr
 * (only when stderr is a terminal), writes into o->out_dir:
 *   runs.csv      one row per (method, configuration) run; header only in shard 1
 *   runs.jsonl    the same as one JSON object per line
 *   summary.txt / summary.json   per method: ATL and MTL min/mean/max, makespan,
 *                 collisions, failed runs, best and worst configuration
 *   fig16.png     ATL and MTL bars per method and configuration (paper Fig. 16)
 *   atl_hist.png  histogram of ATL per method over all runs
 *   <method>_best_<cfg>/, <method>_worst_<cfg>/   frames + final trajectory picture
 * Returns 0 whenever the sweep itself ran (the results say how the runs went), 2 on bad
 * options (one line on stderr), 3 on a system error (fork, pipe, output files). */
int tb_sweep_main(const tb_scenario *sc, const tb_sweep_opts *o);

/* `testbed MAP --merge DIR...`: read the runs.csv of every shard directory (any order),
 * check every row against the scenario and o->samples / o->seed (the configuration
 * name must be the one its rank gives; a (rank, method) twice is an error), and write
 * the same outputs as an unsharded sweep into o->out_dir (runs.csv/jsonl in rank
 * order, summaries, plots, and best/worst pictures when o->pictures, rerun through
 * tb_run). o->methods != 0 keeps only those methods.
 * Completeness: every rank must have a row for every merged method. A directory
 * without runs.csv (a shard that failed or has not finished) and every shard with
 * missing runs are named on stderr, one line each: "shard I/N (ranks A..B)" when the
 * shards' summary.json give N, else the missing rank ranges; then exit 2 and nothing
 * is written (rerun those shards into their directories and merge again).
 * Returns 0, 2 (bad rows, missing shards or options: stderr says which), 3 (I/O). */
int tb_sweep_merge(const tb_scenario *sc, const tb_sweep_opts *o, const char *const *dirs,
                   int n_dirs);

/* ---- What a sweep will do, checked before anything is created (pure, unit-tested and
 * fuzzed). Every bad option or scenario is a return value 2 with one line in err. */
typedef struct tb_sweep_plan {
    tb_method ms[TB_METHOD_COUNT]; /* the methods, in tb_method order */
    int n_ms;
    int64_t count;                 /* configurations in the whole list (tb_sweep_count) */
    int64_t begin, end;            /* this shard's ranks [begin, end) */
    long n_runs;                   /* (end - begin) * n_ms <= TB_SWEEP_MAX_RUNS */
    char dir[TB_SWEEP_OUT_MAX + 32]; /* output directory: o->out_dir or the default */
} tb_sweep_plan;

/* Check o against sc (robots 2..NSPP_MAX_ROBOTS with priorities 1..n; --samples from
 * TB_SWEEP_ENUM_MAX_ROBOTS + 1 robots on; a valid shard; at most TB_SWEEP_MAX_RUNS runs;
 * an output directory of at most TB_SWEEP_OUT_MAX characters) and fill p. Returns 0 or
 * 2 (err: one line). Touches no file. */
int tb_sweep_plan_make(const tb_scenario *sc, const tb_sweep_opts *o, tb_sweep_plan *p, char *err,
                       size_t err_len);

/* The default output directory "build/sweep/<name>" with the name sanitised so that it
 * stays one directory below build/sweep/: every byte other than a letter, digit, '-',
 * '_' or a '.' that is not the first character becomes '_' (no separator, no "..", no
 * hidden directory). Returns 0, or -1 when the name is empty or does not fit in n. */
int tb_sweep_default_dir(const char *name, char *dir, size_t n);

/* ---- Configuration list (pure functions, unit-tested). */

/* Number of configurations of n robots with robot 1 at P1: (n-1)!, or -1 when it does
 * not fit in int64 (n > 21). */
int64_t tb_sweep_full_count(int n);
/* Number of configurations a sweep runs: samples when 0 < samples < full count, else
 * the full count. */
int64_t tb_sweep_count(int n, long samples);
/* Configuration of rank k (0 <= k < tb_sweep_count): cfg[p] = robot number at P(p+1),
 * cfg[0] = 1. Deterministic in (n, samples, seed, k). */
void tb_sweep_config(int n, long samples, uint64_t seed, int64_t k, int *cfg);
/* Inverse of the full list's order: rank of a permutation with cfg[0] = 1. */
int64_t tb_sweep_rank(int n, const int *cfg);
/* Name of a configuration ("1432", or "1-12-5-..." when n > 9). Returns name. */
char *tb_sweep_config_name(int n, const int *cfg, char name[TB_SWEEP_NAME_MAX]);
/* Parse a configuration name back. Returns 0 or -1 (not a permutation with 1 first). */
int tb_sweep_config_parse(const char *name, int n, int *cfg);
/* Ranks [*begin, *end) of shard I/N (1-based I) of a list of count. */
void tb_sweep_shard_range(int64_t count, int index, int count_shards, int64_t *begin, int64_t *end);

/* Apply a configuration to a scenario: out = sc with robot cfg[p] at position P(p+1).
 * Returns 0, or -1 when cfg is not a permutation of the scenario's priorities. */
int tb_sweep_apply(const tb_scenario *sc, const int *cfg, tb_scenario *out);

/* ---- One run's outcome (what a worker sends back; also the CSV/JSON row). */
typedef struct tb_sweep_outcome {
    int64_t rank;
    int method;              /* tb_method */
    int status;              /* 0 ran; else tb_run's return value or -signal (worker crash) */
    int n;
    float len_px[NSPP_MAX_ROBOTS]; /* trajectory length of robot i+1 (by priority), px */
    float atl_px, mtl_px;    /* Eq. 7 and Eq. 8 */
    float makespan_s;        /* time the last robot arrived (or the time limit) */
    int arrived;             /* robots that reached their goal */
    int robot_robot, robot_obstacle; /* collisions (begin-contact events) */
    float min_clearance_px;  /* smallest robot-robot surface gap seen (< 0: overlap) */
    int steps;
    float tis_s[NSPP_TIS_COUNT + 1]; /* time in state, mean s per robot (tis.h; NaN: unknown) */
} tb_sweep_outcome;

/* The run a sweep worker performs: a callback so the engine can be tested without
 * physics. frames_dir NULL = no frames. Returns 0 and fills out (rank and method are
 * set by the engine). */
typedef int (*tb_sweep_runner)(void *ctx, const tb_scenario *sc, tb_method m,
                               const char *frames_dir, tb_sweep_outcome *out);

/* tb_sweep_main with a chosen runner (tests use a kinematic one). */
int tb_sweep_run(const tb_scenario *sc, const tb_sweep_opts *o, tb_sweep_runner run, void *ctx);

/* The merge's reader of one runs.csv, with every row checked (the header, line 1, only
 * as the sweep writes it; 13 + n fields; a known method; the rank a decimal integer
 * below the configuration count and the name the one it gives; status, counts and
 * steps integers in range, arrived <= robots == n; ATL, MTL (NaN only when status != 0)
 * and lengths in 0 ... TB_SWEEP_LEN_MAX_PX, makespan finite and >= 0, clearance finite; no NUL byte, no line longer
 * than TB_SWEEP_LINE_MAX, at most TB_SWEEP_MAX_RUNS rows in *rows). Appends to *rows
 * (realloc'd; *n_rows used, *cap allocated). `path` names the file in messages.
 * Returns 0, 2 (err: "PATH:LINE: what was expected") or 3 (read error, no memory). */
int tb_sweep_read_runs(const tb_scenario *sc, const tb_sweep_opts *o, FILE *f, const char *path,
                       tb_sweep_outcome **rows, long *n_rows, long *cap, char *err,
                       size_t err_len);

#endif
