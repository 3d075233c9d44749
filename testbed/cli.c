/* Command-line parsing and the single-run / sweep dispatch. */
#include "cli.h"

#include <errno.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compile_map.h"
#include "rosmap.h"
#include "run.h"
#include "scenario.h"
#include "sweep.h"

static const char USAGE[] =
    "usage: testbed [options] scenario.json\n"
    "Run an NSPP scenario headless on Box2D physics and print a summary.\n"
    "\n"
    "  --json FILE      also write the summary as JSON to FILE\n"
    "  --frames DIR     write PNG frames to DIR (created) and DIR/final.png (all trajectories)\n"
    "  --every N        a frame every N ticks (default 10)\n"
    "  --events FILE    write the event log to FILE: one JSON object per line (contacts, waits\n"
    "                   and their cause, yields, legs, planner errors; docs/events.md)\n"
    "  --anim FILE      write an animated GIF of the frames (every N ticks) to FILE\n"
    "  --view ROBOT     priority of the robot whose GVD is drawn (default 2, or 1; 0 = none)\n"
    "  --steps N        tick budget (overrides the scenario's \"steps\")\n"
    "  --method NAME    nspp (default), sda, roa, orca or whca (overrides \"method\"); with --sweep\n"
    "                   also a comma list or \"all\"\n"
    "  --faults K=V,... inject faults (over the scenario's \"faults\"; also with --sweep): seed,\n"
    "                   pose_noise_px, heading_noise_rad, pose_latency_s, latency_s, loss,\n"
    "                   wheel_gain, wheel_noise, stall=ROBOT@AT_S (docs/faults.md)\n"
    "  --quiet          no summary table (the exit code says how it went)\n"
    "  --sweep          circle benchmark: every configuration with robot 1 at P1\n"
    "  --jobs N         sweep worker processes (default: online cores)\n"
    "  --shard I/N      run shard I of N of the sweep\n"
    "  --shard-from-env the shard from a Slurm job array (SLURM_ARRAY_TASK_ID - _MIN + 1 of\n"
    "                   SLURM_ARRAY_TASK_COUNT; 0- or 1-based) or else NSPP_SHARD=I/N\n"
    "  --samples S      sweep S seeded configurations instead of all\n"
    "  --seed N         sample seed (default 2021)\n"
    "  --out DIR        sweep output directory, at most 900 characters (default\n"
    "                   build/sweep/<name>, the name with every character but letters,\n"
    "                   digits, '-', '_' and a non-leading '.' replaced by '_')\n"
    "  --no-pictures    sweep: no best/worst frame directories\n"
    "  --merge          testbed MAP --merge DIR... [--out DIR]: merge the runs.csv of shard\n"
    "                   directories into one summary, plots and pictures (give the same\n"
    "                   --samples/--seed the shards used; --method keeps some methods)\n"
    "  --import-ros floor.yaml -o scenario.json [--px-per-m N] [--robots N] [--radius M]\n"
    "                   [--speed M/S] [--speck-cells N] [--seed N]: convert a ROS map_server map\n"
    "                   into a scenario (px) and scenario.png (map and polygons; docs/ros-maps.md)\n"
    "  --help, --version\n"
    "\n"
    "Sweep outputs (in --out): runs.csv and runs.jsonl (one row per run; CSV header only\n"
    "in shard 1), summary.txt and summary.json (per method: ATL/MTL min/mean/max, makespan,\n"
    "runs with collisions, failed runs, best/worst configuration such as NSPP(14632875)),\n"
    "fig16.png (ATL/MTL bars), atl_hist.png, <method>_best_<cfg>/ and <method>_worst_<cfg>/\n"
    "(frames and final.png). Configuration = robot numbers at P1..Pn (file order).\n"
    "\n"
    "Exit: 0 every robot arrived (all trips) with no collision, 1 it ran but did not,\n"
    "2 bad input (one line on stderr, nothing written), 3 system error.\n";

static int bad_opt(const char *opt, const char *what, const char *got)
{
    if (got)
        fprintf(stderr, "testbed: %s: %s, got \"%s\"\n", opt, what, got);
    else
        fprintf(stderr, "testbed: %s: %s\n", opt, what);
    return 2;
}

static int parse_int(const char *s, long lo, long hi, long *out)
{
    if (!s || !*s)
        return -1;
    char *end;
    errno = 0;
    const long v = strtol(s, &end, 10);
    if (errno || *end || v < lo || v > hi)
        return -1;
    *out = v;
    return 0;
}

/* Longest --frames directory: the run loop's path buffers hold it plus
 * "/frame_NNNNNNNNN.png" (testbed/run.c). Longer is an exit 2, never a cut. */
#define TB_FRAMES_DIR_MAX 1000

/* A path argument of 1 ... max characters. Returns 0, or 2 with one line on stderr. */
static int check_path(const char *opt, const char *s, size_t max)
{
    const size_t len = strlen(s);
    if (len == 0 || len > max) {
        fprintf(stderr, "testbed: %s: expected a path of 1 ... %zu characters, got %zu\n", opt, max, len);
        return 2;
    }
    return 0;
}

static tb_scenario g_sc; /* ~40 KiB; one per process */

int tb_cli_main(int argc, char **argv)
{
    tb_run_opts ro = tb_run_opts_default();
    tb_sweep_opts so = tb_sweep_opts_default();
    const char *json = NULL, *file = NULL, *method = NULL, *faults = NULL;
    int sweep = 0, quiet = 0, merge = 0, n_dirs = 0, shard_env = 0;
    const char *dirs[256];
    long v;
    /* testbed --import-ros floor.yaml -o scenario.json [...] (testbed/rosmap.h) */
    for (int i = 1; i < argc; i++)
        if (!strcmp(argv[i], "--import-ros"))
            return tb_rosmap_import_main(argc - 1, argv + 1);
    for (int i = 1; i < argc; i++) /* testbed --compile-map scenario.json -o map.bin (compile_map.h) */
        if (!strcmp(argv[i], "--compile-map"))
            return tb_compile_map_main(argc - 1, argv + 1);
    for (int i = 1; i < argc; i++) {
        const char *a = argv[i];
        const char *arg = i + 1 < argc ? argv[i + 1] : NULL;
#define NEED_ARG()                                             \
    do {                                                       \
        if (!arg)                                              \
            return bad_opt(a, "needs an argument", NULL);      \
        i++;                                                   \
    } while (0)
        if (!strcmp(a, "--help") || !strcmp(a, "-h")) {
            fputs(USAGE, stdout);
            return 0;
        } else if (!strcmp(a, "--version")) {
            printf("testbed %s (NSPP, Box2D 2.4, OSMesa)\n", TB_VERSION);
            return 0;
        } else if (!strcmp(a, "--json")) {
            NEED_ARG();
            if (check_path(a, arg, PATH_MAX - 1))
                return 2;
            json = arg;
        } else if (!strcmp(a, "--frames")) {
            NEED_ARG();
            if (check_path(a, arg, TB_FRAMES_DIR_MAX))
                return 2;
            ro.frames_dir = arg;
        } else if (!strcmp(a, "--events")) {
            NEED_ARG();
            ro.events_path = arg;
        } else if (!strcmp(a, "--anim")) {
            NEED_ARG();
            ro.anim_path = arg;
        } else if (!strcmp(a, "--every")) {
            NEED_ARG();
            if (parse_int(arg, 1, INT_MAX, &v))
                return bad_opt(a, "expected a positive integer", arg);
            ro.every = (int)v;
        } else if (!strcmp(a, "--view")) {
            NEED_ARG();
            if (parse_int(arg, 0, INT_MAX, &v))
                return bad_opt(a, "expected a robot priority (0 = none)", arg);
            ro.view = v == 0 ? -1 : (int)v;
        } else if (!strcmp(a, "--steps")) {
            NEED_ARG();
            if (parse_int(arg, 1, INT_MAX, &v))
                return bad_opt(a, "expected a positive integer", arg);
            ro.steps = (int)v;
            so.steps = (int)v;
        } else if (!strcmp(a, "--faults")) {
            NEED_ARG();
            faults = arg;
        } else if (!strcmp(a, "--method")) {
            NEED_ARG();
            method = arg;
        } else if (!strcmp(a, "--quiet") || !strcmp(a, "-q")) {
            quiet = 1;
        } else if (!strcmp(a, "--sweep")) {
            sweep = 1;
        } else if (!strcmp(a, "--merge")) {
            merge = 1;
        } else if (!strcmp(a, "--jobs")) {
            NEED_ARG();
            if (parse_int(arg, 1, 4096, &v))
                return bad_opt(a, "expected a positive integer", arg);
            so.jobs = (int)v;
        } else if (!strcmp(a, "--shard")) {
            NEED_ARG();
            if (tb_sweep_parse_shard(arg, &so.shard_index, &so.shard_count))
                return bad_opt(a, "expected I/N with 1 <= I <= N", arg);
        } else if (!strcmp(a, "--shard-from-env")) {
            shard_env = 1;
        } else if (!strcmp(a, "--samples")) {
            NEED_ARG();
            if (parse_int(arg, 1, LONG_MAX, &v))
                return bad_opt(a, "expected a positive integer", arg);
            so.samples = v;
        } else if (!strcmp(a, "--seed")) {
            NEED_ARG();
            char *end;
            errno = 0;
            const unsigned long long s = strtoull(arg, &end, 10);
            if (errno || *end || !(*arg >= '0' && *arg <= '9')) /* strtoull takes "-1" as 2^64 - 1 */
                return bad_opt(a, "expected a non-negative integer", arg);
            so.seed = (uint64_t)s;
        } else if (!strcmp(a, "--out")) {
            NEED_ARG();
            if (check_path(a, arg, TB_SWEEP_OUT_MAX))
                return 2;
            so.out_dir = arg;
        } else if (!strcmp(a, "--no-pictures")) {
            so.pictures = false;
        } else if (a[0] == '-' && a[1]) {
            fprintf(stderr, "testbed: %s: unknown option (try --help)\n", a);
            return 2;
        } else if (file && merge) {
            if (n_dirs == (int)(sizeof dirs / sizeof dirs[0]))
                return bad_opt("--merge", "at most 256 directories", a);
            if (check_path("--merge", a, TB_SWEEP_OUT_MAX))
                return 2;
            dirs[n_dirs++] = a;
        } else if (file) {
            fprintf(stderr, "testbed: %s: only one scenario file per run (already have %s)\n", a, file);
            return 2;
        } else {
            if (check_path("scenario file", a, sizeof g_sc.file - 1))
                return 2;
            file = a;
        }
#undef NEED_ARG
    }
    if (!file) {
        fprintf(stderr, "testbed: no scenario file (try --help)\n");
        return 2;
    }
    if (merge && sweep)
        return bad_opt("--merge", "not with --sweep (merge the shard directories afterwards)", NULL);
    if (merge && (n_dirs == 0 || json || ro.frames_dir || so.jobs || so.shard_count != 1))
        return bad_opt("--merge", "expected testbed MAP --merge DIR... [--out DIR] [--samples S --seed N]", NULL);
    if (!sweep && !merge && (so.jobs || so.shard_count != 1 || so.samples || so.out_dir || !so.pictures))
        return bad_opt("--jobs/--shard/--samples/--out/--no-pictures", "only with --sweep", NULL);
    if (shard_env && (!sweep || so.shard_count != 1))
        return bad_opt("--shard-from-env", "only with --sweep and without --shard", NULL);
    if (shard_env) {
        char why[256];
        if (tb_sweep_shard_from_env(&so.shard_index, &so.shard_count, why, sizeof why) != 0)
            return bad_opt("--shard-from-env", why, NULL);
    }
    if ((sweep || merge) && (json || ro.frames_dir || ro.events_path || ro.anim_path))
        return bad_opt("--json/--frames/--events/--anim", "not with --sweep or --merge (the sweep writes into --out)",
                       NULL);

    char err[TB_ERR_MAX];
    if (tb_scenario_load(file, &g_sc, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    if (ro.steps > 0)
        g_sc.steps = ro.steps;
    if (faults) {
        if (tb_faults_parse_kv(faults, &g_sc.faults, err, sizeof err) != 0 ||
            tb_scenario_check(&g_sc, err, sizeof err) != 0) {
            fprintf(stderr, "%s\n", err);
            return 2;
        }
    }

    if (sweep || merge) {
        so.quiet = quiet != 0;
        if (method && tb_sweep_parse_methods(method, &so.methods))
            return bad_opt("--method", "expected nspp, sda, roa, orca, whca, a comma list or \"all\"", method);
        return merge ? tb_sweep_merge(&g_sc, &so, dirs, n_dirs) : tb_sweep_main(&g_sc, &so);
    }
    if (method) {
        tb_method m;
        if (tb_method_parse(method, &m))
            return bad_opt("--method", "expected nspp, sda, roa, orca or whca", method);
        ro.method = (int)m;
    }
    ro.quiet = quiet;

    tb_result *res = calloc(1, sizeof *res);
    if (!res) {
        fprintf(stderr, "testbed: out of memory\n");
        return 3;
    }
    int rc = tb_run(&g_sc, &ro, res);
    if (rc == 0 || rc == 1) {
        if (!quiet)
            tb_result_print(stdout, &g_sc, res);
        if (ro.frames_dir && !quiet)
            printf("frames: %s/frame_NNNNNN.png every %d ticks, %s/final.png\n", ro.frames_dir, ro.every,
                   ro.frames_dir);
        if (ro.anim_path && !quiet)
            printf("animation: %s, %d frames\n", ro.anim_path, res->anim_frames);
        if (ro.events_path && !quiet)
            printf("events: %s, %ld events\n", ro.events_path, res->events);
        if (json && tb_result_write_json(json, &g_sc, res) != 0) {
            fprintf(stderr, "testbed: %s: cannot write: %s\n", json, strerror(errno));
            rc = 3;
        }
    }
    free(res);
    fflush(stdout);
    return rc;
}
