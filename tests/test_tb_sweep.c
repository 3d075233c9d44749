/* Circle-benchmark sweeps (testbed/sweep*.c): configuration list, naming, sharding,
 * applying a configuration to a scenario, the worker-process engine with a kinematic
 * runner (no physics), and real sweeps through tb_run (Box2D). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <sys/wait.h>

#include <cJSON.h>

#include "baselines.h"
#include "cli.h"
#include "plot.h"
#include "scenario.h"
#include "tb_files.h"
#include "sweep.h"
#include "run.h"

/* Fewer 8-robot physics samples under the sanitizers (about 10x slower). */
#if defined(__SANITIZE_ADDRESS__)
#define TB_SWEEP_SAMPLES8 3
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define TB_SWEEP_SAMPLES8 3
#endif
#endif
#ifndef TB_SWEEP_SAMPLES8
#define TB_SWEEP_SAMPLES8 8
#endif

static void test_tb_sweep_counts(void **state)
{
    (void)state;
    assert_int_equal(tb_sweep_full_count(4), 6);
    assert_int_equal(tb_sweep_full_count(8), 5040);
    assert_true(tb_sweep_full_count(16) == 1307674368000LL);
    assert_true(tb_sweep_full_count(32) == -1);
    assert_int_equal(tb_sweep_count(8, 0), 5040);
    assert_int_equal(tb_sweep_count(8, 20), 20);
    assert_int_equal(tb_sweep_count(4, 100), 6); /* more samples than configurations: all */
    assert_int_equal(tb_sweep_count(32, 10), 10);
}

/* Rank k is the k-th permutation in lexicographic order, robot 1 first; rank inverts. */
static void test_tb_sweep_full_list_lexicographic(void **state)
{
    (void)state;
    const char *four[6] = {"1234", "1243", "1324", "1342", "1423", "1432"};
    int cfg[NSPP_MAX_ROBOTS];
    char name[TB_SWEEP_NAME_MAX];
    for (int k = 0; k < 6; k++) {
        tb_sweep_config(4, 0, 1, k, cfg);
        assert_string_equal(tb_sweep_config_name(4, cfg, name), four[k]);
        assert_int_equal(tb_sweep_rank(4, cfg), k);
    }
    char prev[TB_SWEEP_NAME_MAX] = "";
    for (int k = 0; k < 5040; k++) {
        tb_sweep_config(8, 0, 1, k, cfg);
        assert_int_equal(cfg[0], 1);
        int seen = 0;
        for (int p = 0; p < 8; p++)
            seen |= 1 << cfg[p];
        assert_int_equal(seen, 0x1FE);
        tb_sweep_config_name(8, cfg, name);
        assert_true(strcmp(prev, name) < 0);
        strcpy(prev, name);
        assert_int_equal(tb_sweep_rank(8, cfg), k);
    }
    assert_string_equal(prev, "18765432");
}

static void test_tb_sweep_names_parse(void **state)
{
    (void)state;
    int cfg[NSPP_MAX_ROBOTS];
    char name[TB_SWEEP_NAME_MAX];
    assert_int_equal(tb_sweep_config_parse("14632875", 8, cfg), 0);
    assert_int_equal(cfg[1], 4);
    assert_int_equal(cfg[7], 5);
    assert_string_equal(tb_sweep_config_name(8, cfg, name), "14632875");
    assert_int_equal(tb_sweep_config_parse("1432", 4, cfg), 0);
    assert_int_equal(tb_sweep_config_parse("4132", 4, cfg), -1); /* robot 1 not at P1 */
    assert_int_equal(tb_sweep_config_parse("1442", 4, cfg), -1); /* not a permutation */
    assert_int_equal(tb_sweep_config_parse("143", 4, cfg), -1);
    assert_int_equal(tb_sweep_config_parse("14325", 4, cfg), -1);
    int big[16];
    for (int i = 0; i < 16; i++)
        big[i] = i == 0 ? 1 : 17 - i;
    tb_sweep_config_name(16, big, name);
    assert_string_equal(name, "1-16-15-14-13-12-11-10-9-8-7-6-5-4-3-2");
    assert_int_equal(tb_sweep_config_parse(name, 16, cfg), 0);
    assert_memory_equal(cfg, big, sizeof big);
}

static void test_tb_sweep_shards_partition(void **state)
{
    (void)state;
    const int64_t counts[] = {0, 1, 6, 7, 5040, 1000003};
    for (size_t c = 0; c < sizeof counts / sizeof counts[0]; c++)
        for (int shards = 1; shards <= 9; shards++) {
            int64_t expect = 0, lo = INT64_MAX, hi = 0;
            for (int i = 1; i <= shards; i++) {
                int64_t b, e;
                tb_sweep_shard_range(counts[c], i, shards, &b, &e);
                assert_true(b == expect); /* contiguous, in order */
                assert_true(e >= b);
                lo = (e - b) < lo ? e - b : lo;
                hi = (e - b) > hi ? e - b : hi;
                expect = e;
            }
            assert_true(expect == counts[c]);
            assert_true(hi - lo <= 1);
        }
    int i, n;
    assert_int_equal(tb_sweep_parse_shard("2/5", &i, &n), 0);
    assert_int_equal(i, 2);
    assert_int_equal(n, 5);
    assert_int_equal(tb_sweep_parse_shard("0/5", &i, &n), -1);
    assert_int_equal(tb_sweep_parse_shard("6/5", &i, &n), -1);
    assert_int_equal(tb_sweep_parse_shard("2", &i, &n), -1);
    assert_int_equal(tb_sweep_parse_shard("2/5x", &i, &n), -1);
    unsigned mask;
    assert_int_equal(tb_sweep_parse_methods("all", &mask), 0);
    assert_int_equal(mask, (1u << TB_METHOD_COUNT) - 1u);
    assert_int_equal(tb_sweep_parse_methods("sda,orca", &mask), 0);
    assert_int_equal(mask, (1u << TB_METHOD_SDA) | (1u << TB_METHOD_ORCA));
    assert_int_equal(tb_sweep_parse_methods("sda,,orca", &mask), -1);
    assert_int_equal(tb_sweep_parse_methods("rvo", &mask), -1);
}

/* Samples: deterministic in the seed, distinct while indexable, valid permutations. */
static void test_tb_sweep_samples_seeded(void **state)
{
    (void)state;
    int a[NSPP_MAX_ROBOTS], b[NSPP_MAX_ROBOTS];
    static int64_t ranks[500];
    for (int k = 0; k < 500; k++) {
        tb_sweep_config(8, 500, 7, k, a);
        tb_sweep_config(8, 500, 7, k, b);
        assert_memory_equal(a, b, 8 * sizeof(int));
        ranks[k] = tb_sweep_rank(8, a);
        for (int j = 0; j < k; j++)
            assert_true(ranks[j] != ranks[k]);
    }
    tb_sweep_config(8, 500, 8, 0, b);
    tb_sweep_config(8, 500, 7, 0, a);
    int same = memcmp(a, b, 8 * sizeof(int)) == 0;
    tb_sweep_config(8, 500, 8, 1, b);
    tb_sweep_config(8, 500, 7, 1, a);
    same &= memcmp(a, b, 8 * sizeof(int)) == 0;
    assert_false(same); /* another seed, another sample */
    for (int k = 0; k < 50; k++) {
        tb_sweep_config(32, 50, 7, k, a);
        int seen[33] = {0};
        assert_int_equal(a[0], 1);
        for (int p = 0; p < 32; p++) {
            assert_true(a[p] >= 1 && a[p] <= 32);
            assert_false(seen[a[p]]);
            seen[a[p]] = 1;
        }
    }
}

/* Paper naming: NSPP(1432) on four robots puts robot 4 at the second position (the
 * paper's P3), robot 3 at the third (P5), robot 2 at the fourth (P7). */
static void test_tb_sweep_apply_paper_naming(void **state)
{
    (void)state;
    static tb_scenario sc, out;
    char err[TB_ERR_MAX];
    assert_int_equal(tb_scenario_load("maps/circle4.json", &sc, err, sizeof err), 0);
    int cfg[4];
    assert_int_equal(tb_sweep_config_parse("1432", 4, cfg), 0);
    assert_int_equal(tb_sweep_apply(&sc, cfg, &out), 0);
    assert_int_equal(out.n_robots, 4);
    for (int p = 0; p < 4; p++) {
        assert_int_equal(out.robots[p].priority, cfg[p]);
        assert_float_equal(out.robots[p].start.x, sc.robots[p].start.x, 1e-6f);
        assert_float_equal(out.robots[p].goal.y, sc.robots[p].goal.y, 1e-6f);
        assert_float_equal(out.robots[p].heading_deg, sc.robots[p].heading_deg, 1e-6f);
    }
    char msg[TB_ERR_MAX];
    assert_int_equal(tb_scenario_check(&out, msg, sizeof msg), 0);
    int bad[4] = {1, 4, 4, 2};
    assert_int_equal(tb_sweep_apply(&sc, bad, &out), -1);
    /* The bigger maps load and are circle benchmarks with 16 and 32 robots. */
    assert_int_equal(tb_scenario_load("maps/circle16.json", &sc, err, sizeof err), 0);
    assert_int_equal(sc.n_robots, 16);
    assert_int_equal(tb_scenario_load("maps/circle32.json", &sc, err, sizeof err), 0);
    assert_int_equal(sc.n_robots, 32);
}

/* ---- engine with a kinematic runner (baselines on unicycle kinematics) */
typedef struct fake_ctx {
    int crash_rank; /* worker exits on this rank, -1 none */
} fake_ctx;

static int kinematic_runner(void *vctx, const tb_scenario *sc, tb_method m, const char *frames,
                            tb_sweep_outcome *out)
{
    fake_ctx *ctx = vctx;
    tb_agent ag[NSPP_MAX_ROBOTS];
    nspp_wheels w[NSPP_MAX_ROBOTS];
    tb_baseline_state st;
    int n = sc->n_robots;
    (void)frames;
    if (ctx && ctx->crash_rank >= 0 && sc->robots[1].priority == 4 && sc->robots[2].priority == 2)
        _exit(7); /* "1423": rank 4 */
    memset(ag, 0, sizeof ag);
    for (int i = 0; i < n; i++) {
        ag[i].pos = sc->robots[i].start;
        ag[i].goal = sc->robots[i].goal;
        ag[i].heading_rad = sc->robots[i].heading_deg * NSPP_PI / 180.0f;
        ag[i].radius_px = sc->robots[i].radius_px;
        ag[i].speed_px_s = sc->robots[i].speed_px_s;
        ag[i].priority = sc->robots[i].priority;
    }
    tb_baseline_reset(&st, n);
    out->min_clearance_px = 1e30f;
    int t;
    for (t = 0; t < sc->steps; t++) {
        tb_baseline_step(m, &st, ag, n, sc->tick_s, w);
        bool all = true;
        for (int i = 0; i < n; i++) {
            float v = 0.5f * (w[i].vr + w[i].vl), om = (w[i].vr - w[i].vl) / (2.0f * ag[i].radius_px);
            nspp_vec p0 = ag[i].pos;
            ag[i].pos.x += v * cosf(ag[i].heading_rad) * sc->tick_s;
            ag[i].pos.y += v * sinf(ag[i].heading_rad) * sc->tick_s;
            ag[i].heading_rad += om * sc->tick_s;
            ag[i].vel = (nspp_vec){(ag[i].pos.x - p0.x) / sc->tick_s, (ag[i].pos.y - p0.y) / sc->tick_s};
            out->len_px[ag[i].priority - 1] += hypotf(ag[i].pos.x - p0.x, ag[i].pos.y - p0.y);
            if (!ag[i].arrived && hypotf(ag[i].goal.x - ag[i].pos.x, ag[i].goal.y - ag[i].pos.y) < 2.0f) {
                ag[i].arrived = true;
                out->arrived++;
                out->makespan_s = (float)(t + 1) * sc->tick_s;
            }
            all &= ag[i].arrived;
        }
        for (int i = 0; i < n; i++)
            for (int j = i + 1; j < n; j++) {
                float g = hypotf(ag[i].pos.x - ag[j].pos.x, ag[i].pos.y - ag[j].pos.y) -
                          ag[i].radius_px - ag[j].radius_px;
                out->min_clearance_px = fminf(out->min_clearance_px, g);
            }
        if (all)
            break;
    }
    tb_baseline_free(&st);
    out->steps = t;
    float sum = 0.0f, mx = 0.0f;
    for (int i = 0; i < n; i++) {
        sum += out->len_px[i];
        mx = fmaxf(mx, out->len_px[i]);
    }
    out->atl_px = sum / (float)n;
    out->mtl_px = mx;
    return 0;
}

static int count_lines(const char *s)
{
    int n = 0;
    for (; s && *s; s++)
        n += *s == '\n';
    return n;
}

/* Sweep options of these tests: the given methods into out_dir (NULL: the default
 * directory), 2 workers, no console output or pictures, 3 000 steps at most. */
static tb_sweep_opts quiet_opts(unsigned methods, const char *out_dir)
{
    tb_sweep_opts o = tb_sweep_opts_default();
    o.methods = methods;
    o.jobs = 2;
    o.out_dir = out_dir;
    o.quiet = true;
    o.pictures = false;
    o.steps = 3000;
    return o;
}

static void make_tmp(char *dir, size_t n, const char *tag)
{
    snprintf(dir, n, "/tmp/tb_sweep_test_%d_%s", (int)getpid(), tag);
}

static void test_tb_sweep_engine_kinematic_all_methods(void **state)
{
    (void)state;
    static tb_scenario sc;
    char err[TB_ERR_MAX], dir[256], path[400];
    assert_int_equal(tb_scenario_load("maps/circle4.json", &sc, err, sizeof err), 0);
    make_tmp(dir, sizeof dir, "all");
    tb_sweep_opts o = quiet_opts((1u << TB_METHOD_COUNT) - 1u, dir);
    assert_int_equal(tb_sweep_run(&sc, &o, kinematic_runner, NULL), 0);
    snprintf(path, sizeof path, "%s/runs.csv", dir);
    char *csv = slurp(path);
    assert_non_null(csv);
    assert_int_equal(count_lines(csv), 1 + 6 * TB_METHOD_COUNT);
    assert_non_null(strstr(csv, "\nnspp,1234,0,0,4,4,"));
    assert_non_null(strstr(csv, "\norca,1432,5,0,4,4,"));
    snprintf(path, sizeof path, "%s/runs.jsonl", dir);
    char *js = slurp(path);
    assert_non_null(js);
    assert_int_equal(count_lines(js), 6 * TB_METHOD_COUNT);
    snprintf(path, sizeof path, "%s/summary.json", dir);
    char *sum = slurp(path);
    assert_non_null(sum);
    assert_non_null(strstr(sum, "\"method\":\"orca\""));
    assert_non_null(strstr(sum, "reconstruction"));
    snprintf(path, sizeof path, "%s/fig16.png", dir);
    assert_int_equal(access(path, R_OK), 0);
    snprintf(path, sizeof path, "%s/atl_hist.png", dir);
    assert_int_equal(access(path, R_OK), 0);

    /* Shards 1/3, 2/3, 3/3 concatenated = the unsharded runs.csv. */
    size_t total = 0;
    char *cat = calloc(strlen(csv) + 1, 1);
    for (int i = 1; i <= 3; i++) {
        char sdir[300];
        snprintf(sdir, sizeof sdir, "%s_shard%d", dir, i);
        o.out_dir = sdir;
        o.shard_index = i;
        o.shard_count = 3;
        o.jobs = 1 + (i % 2);
        assert_int_equal(tb_sweep_run(&sc, &o, kinematic_runner, NULL), 0);
        snprintf(path, sizeof path, "%s/runs.csv", sdir);
        char *part = slurp(path);
        assert_non_null(part);
        assert_true(total + strlen(part) <= strlen(csv));
        memcpy(cat + total, part, strlen(part));
        total += strlen(part);
        free(part);
    }
    assert_string_equal(cat, csv);
    free(cat);
    free(csv);
    free(js);
    free(sum);
}

/* A worker that dies is recorded as a failed run and replaced; the others complete. */
static void test_tb_sweep_engine_survives_worker_crash(void **state)
{
    (void)state;
    static tb_scenario sc;
    char err[TB_ERR_MAX], dir[256], path[400];
    assert_int_equal(tb_scenario_load("maps/circle4.json", &sc, err, sizeof err), 0);
    make_tmp(dir, sizeof dir, "crash");
    tb_sweep_opts o = quiet_opts(1u << TB_METHOD_ROA, dir);
    fake_ctx ctx = {4};
    assert_int_equal(tb_sweep_run(&sc, &o, kinematic_runner, &ctx), 0);
    snprintf(path, sizeof path, "%s/runs.csv", dir);
    char *csv = slurp(path);
    assert_non_null(csv);
    assert_int_equal(count_lines(csv), 1 + 6);
    assert_non_null(strstr(csv, "\nroa,1423,4,-1000,0,"));
    assert_non_null(strstr(csv, "\nroa,1432,5,0,4,"));
    free(csv);
}

static void test_tb_sweep_bad_options(void **state)
{
    (void)state;
    static tb_scenario sc;
    char err[TB_ERR_MAX];
    assert_int_equal(tb_scenario_load("maps/circle32.json", &sc, err, sizeof err), 0);
    tb_sweep_opts o = tb_sweep_opts_default();
    o.quiet = true;
    o.out_dir = "/tmp";
    assert_int_equal(tb_sweep_run(&sc, &o, kinematic_runner, NULL), 2); /* 31! needs --samples */
    o.shard_index = 3;
    o.shard_count = 2;
    o.samples = TB_SWEEP_SAMPLES8;
    assert_int_equal(tb_sweep_run(&sc, &o, kinematic_runner, NULL), 2);
}

/* Plot primitives: text and bars land where they should. */
static void test_tb_sweep_plot_primitives(void **state)
{
    (void)state;
    tb_rgb white = {255, 255, 255}, red = {255, 0, 0};
    tb_image *im = tb_image_new(40, 20, white);
    assert_non_null(im);
    tb_draw_rect(im, 2, 2, 5, 5, red);
    assert_int_equal(tb_image_get(im, 4, 4).r, 255);
    assert_int_equal(tb_image_get(im, 4, 4).g, 0);
    assert_int_equal(tb_image_get(im, 5, 5).g, 255);
    tb_draw_line(im, 0, 19, 39, 0, red);
    assert_int_equal(tb_image_get(im, 0, 19).g, 0);
    assert_int_equal(tb_image_get(im, 39, 0).g, 0);
    int w = tb_draw_text(im, 10, 10, "1", 1, red);
    assert_int_equal(w, 5);
    assert_int_equal(tb_image_get(im, 12, 10).g, 0); /* top of the "1" stem */
    assert_int_equal(tb_text_width("ATL", 2), (6 * 3 - 1) * 2);
    tb_image_put(im, 100, 100, red); /* clipped, no crash */
    tb_image_free(im);
}

/* Merging shard directories (testbed --merge): 8-robot seeded sample in 3 shards,
 * merged out of order, gives the unsharded runs.csv, runs.jsonl and summary table;
 * a shard twice, other --samples, or a missing directory are refused. */
static void test_tb_sweep_merge_shards(void **state)
{
    (void)state;
    static tb_scenario sc;
    char err[TB_ERR_MAX], dir[256], path[400], sdir[3][300], mdir[300];
    assert_int_equal(tb_scenario_load("maps/circle8.json", &sc, err, sizeof err), 0);
    make_tmp(dir, sizeof dir, "merge");
    tb_sweep_opts o = quiet_opts((1u << TB_METHOD_ROA) | (1u << TB_METHOD_ORCA), dir);
    o.samples = 10;
    o.seed = 7;
    assert_int_equal(tb_sweep_run(&sc, &o, kinematic_runner, NULL), 0);
    for (int i = 0; i < 3; i++) {
        snprintf(sdir[i], sizeof sdir[i], "%s_s%d", dir, i + 1);
        o.out_dir = sdir[i];
        o.shard_index = i + 1;
        o.shard_count = 3;
        assert_int_equal(tb_sweep_run(&sc, &o, kinematic_runner, NULL), 0);
    }
    tb_sweep_opts mo = tb_sweep_opts_default();
    mo.samples = 10;
    mo.seed = 7;
    mo.quiet = true;
    mo.pictures = false;
    snprintf(mdir, sizeof mdir, "%s_merged", dir);
    mo.out_dir = mdir;
    const char *order[3] = {sdir[2], sdir[0], sdir[1]};
    assert_int_equal(tb_sweep_merge(&sc, &mo, order, 3), 0);
    const char *files[2] = {"runs.csv", "runs.jsonl"};
    for (int k = 0; k < 2; k++) {
        snprintf(path, sizeof path, "%s/%s", dir, files[k]);
        char *want = slurp(path);
        snprintf(path, sizeof path, "%s/%s", mdir, files[k]);
        char *got = slurp(path);
        assert_non_null(want);
        assert_non_null(got);
        assert_string_equal(got, want);
        free(want);
        free(got);
    }
    /* The summary's rows name the same best/worst configurations. */
    snprintf(path, sizeof path, "%s/summary.json", dir);
    char *sw = slurp(path);
    snprintf(path, sizeof path, "%s/summary.json", mdir);
    char *sg = slurp(path);
    assert_non_null(sw);
    assert_non_null(sg);
    const char *bw = strstr(sw, "\"best\""), *bg = strstr(sg, "\"best\"");
    assert_non_null(bw);
    assert_non_null(bg);
    assert_memory_equal(bw, bg, 40);
    assert_non_null(strstr(sg, "\"runs\":10,"));
    /* The whole summary: its means come from the per-run values as runs.csv has them. */
    assert_string_equal(sg, sw);
    free(sw);
    free(sg);
    snprintf(path, sizeof path, "%s/fig16.png", mdir);
    assert_int_equal(access(path, R_OK), 0);
    /* Only one method. */
    mo.methods = 1u << TB_METHOD_ORCA;
    assert_int_equal(tb_sweep_merge(&sc, &mo, order, 3), 0);
    snprintf(path, sizeof path, "%s/runs.csv", mdir);
    char *one = slurp(path);
    assert_non_null(one);
    assert_int_equal(count_lines(one), 1 + 10);
    assert_null(strstr(one, "\nroa,"));
    free(one);
    mo.methods = 0;
    /* Refused: a shard twice, another seed, a missing directory (a shard that failed:
     * test_tb_sweep_merge_names_missing_shards). */
    const char *twice[2] = {sdir[0], sdir[0]};
    assert_int_equal(tb_sweep_merge(&sc, &mo, twice, 2), 2);
    mo.seed = 8;
    assert_int_equal(tb_sweep_merge(&sc, &mo, order, 3), 2);
    mo.seed = 7;
    const char *missing[1] = {"/nonexistent/tb_sweep_merge"};
    assert_int_equal(tb_sweep_merge(&sc, &mo, missing, 1), 2);
}

/* ---- Sweeps beyond one machine: shard from the scheduler's environment, a merge that
 * names failed or missing shards, the GNU parallel script. */
static const char *const SHARD_VARS[] = {"SLURM_ARRAY_TASK_ID", "SLURM_ARRAY_TASK_MIN",
                                         "SLURM_ARRAY_TASK_MAX", "SLURM_ARRAY_TASK_COUNT",
                                         "NSPP_SHARD"};

static void shard_env_clear(void)
{
    for (size_t k = 0; k < sizeof SHARD_VARS / sizeof SHARD_VARS[0]; k++)
        unsetenv(SHARD_VARS[k]);
}

/* A Slurm array task: NULL leaves a variable unset. */
static void shard_env_slurm(const char *id, const char *lo, const char *hi, const char *count)
{
    const char *v[4] = {id, lo, hi, count};
    shard_env_clear();
    for (int k = 0; k < 4; k++)
        if (v[k])
            setenv(SHARD_VARS[k], v[k], 1);
}

/* 0 with I/N, or -1 with err; index and count untouched on error. */
static int shard_env_get(int *i, int *n, char *err, size_t err_size)
{
    *i = *n = -7;
    err[0] = '\0';
    int rc = tb_sweep_shard_from_env(i, n, err, err_size);
    if (rc != 0) {
        assert_int_equal(*i, -7);
        assert_int_equal(*n, -7);
        assert_true(strlen(err) > 10);
    }
    return rc;
}

static void test_tb_sweep_shard_from_env(void **state)
{
    (void)state;
    int i, n;
    char err[256], id[16], id1[16], id10[16];
    shard_env_clear();
    assert_int_equal(shard_env_get(&i, &n, err, sizeof err), -1);
    assert_non_null(strstr(err, "SLURM_ARRAY_TASK_ID"));
    assert_non_null(strstr(err, "NSPP_SHARD=I/N"));
    /* --array=0-3, --array=1-4 and --array=10-13 give the same shards 1/4 .. 4/4. */
    for (int t = 0; t < 4; t++) {
        snprintf(id, sizeof id, "%d", t);
        snprintf(id1, sizeof id1, "%d", t + 1);
        snprintf(id10, sizeof id10, "%d", t + 10);
        shard_env_slurm(id, "0", "3", "4");
        assert_int_equal(shard_env_get(&i, &n, err, sizeof err), 0);
        assert_int_equal(i, t + 1);
        assert_int_equal(n, 4);
        shard_env_slurm(id1, "1", "4", "4");
        assert_int_equal(shard_env_get(&i, &n, err, sizeof err), 0);
        assert_int_equal(i, t + 1);
        assert_int_equal(n, 4);
        shard_env_slurm(id10, "10", "13", "4");
        assert_int_equal(shard_env_get(&i, &n, err, sizeof err), 0);
        assert_int_equal(i, t + 1);
        assert_int_equal(n, 4);
    }
    shard_env_slurm("2", "1", NULL, "4"); /* no _MAX: MIN and COUNT suffice */
    assert_int_equal(shard_env_get(&i, &n, err, sizeof err), 0);
    assert_int_equal(i, 2);
    assert_int_equal(n, 4);
    /* A step (--array=1-7:2) or a list with gaps (--array=1,3,5,7): not one range. */
    shard_env_slurm("3", "1", "7", "4");
    assert_int_equal(shard_env_get(&i, &n, err, sizeof err), -1);
    assert_non_null(strstr(err, "contiguous"));
    /* Inconsistent or malformed variables. */
    shard_env_slurm("5", "1", "4", "4");
    assert_int_equal(shard_env_get(&i, &n, err, sizeof err), -1);
    shard_env_slurm("0", "1", "4", "4");
    assert_int_equal(shard_env_get(&i, &n, err, sizeof err), -1);
    shard_env_slurm("1", "1", "0", "0");
    assert_int_equal(shard_env_get(&i, &n, err, sizeof err), -1);
    shard_env_slurm("x", "1", "4", "4");
    assert_int_equal(shard_env_get(&i, &n, err, sizeof err), -1);
    assert_non_null(strstr(err, "SLURM_ARRAY_TASK_ID=\"x\""));
    shard_env_slurm("2", "1", "4", "-4");
    assert_int_equal(shard_env_get(&i, &n, err, sizeof err), -1);
    assert_non_null(strstr(err, "SLURM_ARRAY_TASK_COUNT"));
    shard_env_slurm("2", NULL, NULL, NULL);
    assert_int_equal(shard_env_get(&i, &n, err, sizeof err), -1);
    assert_non_null(strstr(err, "SLURM_ARRAY_TASK_COUNT"));
    shard_env_slurm("2", NULL, "4", "4");
    assert_int_equal(shard_env_get(&i, &n, err, sizeof err), -1);
    assert_non_null(strstr(err, "SLURM_ARRAY_TASK_MIN"));
    /* The fallback for other schedulers: NSPP_SHARD=I/N. */
    shard_env_clear();
    setenv("NSPP_SHARD", "3/8", 1);
    assert_int_equal(shard_env_get(&i, &n, err, sizeof err), 0);
    assert_int_equal(i, 3);
    assert_int_equal(n, 8);
    const char *bad[] = {"9/8", "0/8", "3", "3/8/1", "a/b", "3/"};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        setenv("NSPP_SHARD", bad[k], 1);
        assert_int_equal(shard_env_get(&i, &n, err, sizeof err), -1);
        assert_non_null(strstr(err, "NSPP_SHARD"));
    }
    setenv("NSPP_SHARD", "", 1); /* empty = unset */
    assert_int_equal(shard_env_get(&i, &n, err, sizeof err), -1);
    /* Both: they must agree (a stale NSPP_SHARD exported into every array task). */
    shard_env_slurm("2", "1", "4", "4");
    setenv("NSPP_SHARD", "2/4", 1);
    assert_int_equal(shard_env_get(&i, &n, err, sizeof err), 0);
    assert_int_equal(i, 2);
    setenv("NSPP_SHARD", "1/4", 1);
    assert_int_equal(shard_env_get(&i, &n, err, sizeof err), -1);
    assert_non_null(strstr(err, "NSPP_SHARD=1/4"));
    shard_env_clear();
}

/* Run f(a) with stderr into a file; returns what it wrote (caller frees). */
static char *capture_stderr(const char *file, int (*f)(void *), void *a, int *rc)
{
    fflush(stderr);
    int saved = dup(2);
    FILE *out = fopen(file, "w");
    assert_non_null(out);
    dup2(fileno(out), 2);
    *rc = f(a);
    fflush(stderr);
    dup2(saved, 2);
    close(saved);
    fclose(out);
    return slurp(file);
}

/* `testbed --sweep --shard-from-env` in-process: task 1 of a 0-based array of 4 is
 * shard 2/4 (ranks 1..2 of circle4's 6); without a shard in the environment, or
 * together with --shard, it is exit 2 with nothing written. */
typedef struct cli_call {
    int argc;
    char **argv;
} cli_call;

static int cli_call_run(void *p)
{
    cli_call *c = p;
    return tb_cli_main(c->argc, c->argv);
}

static void test_tb_sweep_cli_shard_from_env(void **state)
{
    (void)state;
    char dir[256], path[400], log[400];
    make_tmp(dir, sizeof dir, "cli_env");
    snprintf(log, sizeof log, "%s.log", dir);
    char *argv[] = {"testbed", "maps/circle4.json", "--sweep", "--shard-from-env", "--method",
                    "nspp", "--no-pictures", "--quiet", "--jobs", "2", "--out", dir, NULL, NULL};
    cli_call c = {12, argv};
    int rc;
    shard_env_clear();
    char *msg = capture_stderr(log, cli_call_run, &c, &rc);
    assert_int_equal(rc, 2);
    assert_non_null(msg);
    assert_non_null(strstr(msg, "testbed: --shard-from-env: "));
    assert_int_equal(count_lines(msg), 1);
    free(msg);
    assert_int_not_equal(access(dir, F_OK), 0); /* nothing written */
    shard_env_slurm("1", "0", "3", "4");
    argv[12] = "--shard";
    argv[13] = "2/4";
    c.argc = 14;
    msg = capture_stderr(log, cli_call_run, &c, &rc);
    assert_int_equal(rc, 2);
    assert_non_null(strstr(msg, "without --shard"));
    free(msg);
    c.argc = 12;
    assert_int_equal(tb_cli_main(c.argc, c.argv), 0);
    shard_env_clear();
    snprintf(path, sizeof path, "%s/runs.csv", dir);
    char *csv = slurp(path);
    assert_non_null(csv);
    assert_int_equal(count_lines(csv), 2); /* no header: not shard 1 */
    assert_int_equal(strncmp(csv, "nspp,1243,1,0,4,4,", 18), 0);
    assert_non_null(strstr(csv, "\nnspp,1324,2,0,4,4,"));
    free(csv);
    snprintf(path, sizeof path, "%s/summary.json", dir);
    char *sum = slurp(path);
    assert_non_null(sum);
    assert_non_null(strstr(sum, "\"shard\":\"2/4\""));
    free(sum);
}

typedef struct merge_call {
    const tb_scenario *sc;
    const tb_sweep_opts *o;
    const char *const *dirs;
    int n;
} merge_call;

static int merge_call_run(void *p)
{
    merge_call *m = p;
    return tb_sweep_merge(m->sc, m->o, m->dirs, m->n);
}

static void assert_same_file(const char *dir_a, const char *dir_b, const char *name)
{
    char path[400];
    snprintf(path, sizeof path, "%s/%s", dir_a, name);
    char *a = slurp(path);
    snprintf(path, sizeof path, "%s/%s", dir_b, name);
    char *b = slurp(path);
    assert_non_null(a);
    assert_non_null(b);
    assert_string_equal(a, b);
    free(a);
    free(b);
}

/* A failed shard (no directory) and a cut-off one (its last row lost) are each named
 * with their ranks, exit 2, nothing written; without the shards' summary.json the
 * missing rank ranges are named instead. Rerunning just those two shards and merging
 * again gives the unsharded runs.csv, runs.jsonl and summary.json byte for byte. */
static void test_tb_sweep_merge_names_missing_shards(void **state)
{
    (void)state;
    static tb_scenario sc;
    char err[TB_ERR_MAX], dir[256], ref[300], mdir[300], path[400], log[400];
    char sdir[4][300];
    assert_int_equal(tb_scenario_load("maps/circle4.json", &sc, err, sizeof err), 0);
    make_tmp(dir, sizeof dir, "missing");
    snprintf(ref, sizeof ref, "%s/ref", dir);
    snprintf(mdir, sizeof mdir, "%s/merged", dir);
    snprintf(log, sizeof log, "%s/merge.log", dir);
    tb_sweep_opts o = quiet_opts((1u << TB_METHOD_COUNT) - 1u, ref);
    assert_int_equal(tb_sweep_run(&sc, &o, kinematic_runner, NULL), 0);
    const char *dirs[4];
    for (int i = 0; i < 4; i++) {
        snprintf(sdir[i], sizeof sdir[i], "%s/shard-%d", dir, i + 1);
        dirs[i] = sdir[i];
        o.out_dir = sdir[i];
        o.shard_index = i + 1;
        o.shard_count = 4;
        assert_int_equal(tb_sweep_run(&sc, &o, kinematic_runner, NULL), 0);
    }
    /* Shard 3/4 (rank 3) failed before writing; shard 2/4 (ranks 1..2) lost a row. */
    char cmd[1200];
    snprintf(cmd, sizeof cmd, "rm -rf '%s' && sed -i '$d' '%s/runs.csv'", sdir[2], sdir[1]);
    assert_int_equal(system(cmd), 0);
    tb_sweep_opts mo = tb_sweep_opts_default();
    mo.quiet = true;
    mo.pictures = false;
    mo.out_dir = mdir;
    merge_call m = {&sc, &mo, dirs, 4};
    int rc;
    char *msg = capture_stderr(log, merge_call_run, &m, &rc);
    assert_int_equal(rc, 2);
    assert_non_null(msg);
    snprintf(path, sizeof path, "sweep: %s/runs.csv: ", sdir[2]);
    assert_non_null(strstr(msg, path));
    char want[160];
    snprintf(want, sizeof want, "sweep: shard 2/4 (ranks 1..2): 1 of %d runs missing;", 2 * TB_METHOD_COUNT);
    assert_non_null(strstr(msg, want));
    snprintf(want, sizeof want, "sweep: shard 3/4 (ranks 3..3): %d of %d runs missing;", TB_METHOD_COUNT,
             TB_METHOD_COUNT);
    assert_non_null(strstr(msg, want));
    assert_non_null(strstr(msg, "--shard 3/4"));
    assert_null(strstr(msg, "shard 1/4"));
    assert_null(strstr(msg, "shard 4/4"));
    snprintf(want, sizeof want, "%d of %d runs missing", 1 + TB_METHOD_COUNT, 6 * TB_METHOD_COUNT);
    assert_non_null(strstr(msg, want));
    assert_int_equal(count_lines(msg), 4);
    free(msg);
    assert_int_not_equal(access(mdir, F_OK), 0); /* nothing written */
    /* No summary.json to give the split: the rank range 2..3 (1 + one run a method). */
    snprintf(cmd, sizeof cmd, "rm -f '%s/summary.json' '%s/summary.json' '%s/summary.json'",
             sdir[0], sdir[1], sdir[3]);
    assert_int_equal(system(cmd), 0);
    msg = capture_stderr(log, merge_call_run, &m, &rc);
    assert_int_equal(rc, 2);
    snprintf(want, sizeof want, "sweep: ranks 2..3: %d runs missing\n", 1 + TB_METHOD_COUNT);
    assert_non_null(strstr(msg, want));
    assert_null(strstr(msg, "shard 2/4"));
    free(msg);
    /* Only the shard's methods: nspp of rank 3 is still missing. */
    mo.methods = 1u << TB_METHOD_NSPP;
    msg = capture_stderr(log, merge_call_run, &m, &rc);
    assert_int_equal(rc, 2);
    assert_non_null(strstr(msg, "sweep: ranks 3..3: 1 runs missing\n"));
    assert_non_null(strstr(msg, "1 of 6 runs missing"));
    free(msg);
    mo.methods = 0;
    /* Rerun shards 2/4 and 3/4 alone, merge again. */
    for (int i = 1; i <= 2; i++) {
        o.out_dir = sdir[i];
        o.shard_index = i + 1;
        assert_int_equal(tb_sweep_run(&sc, &o, kinematic_runner, NULL), 0);
    }
    msg = capture_stderr(log, merge_call_run, &m, &rc);
    assert_int_equal(rc, 0);
    assert_string_equal(msg, "");
    free(msg);
    assert_same_file(ref, mdir, "runs.csv");
    assert_same_file(ref, mdir, "runs.jsonl");
    assert_same_file(ref, mdir, "summary.json");
}

/* Per-run values whose CSV rounding moves the mean across a print boundary: ATL
 * 500.0049 twice and 500.0102 once per three ranks (CSV 500.00, 500.00, 500.01: mean
 * 500.003; unrounded mean 500.007). */
static int rounding_runner(void *ctx, const tb_scenario *sc, tb_method m, const char *frames,
                           tb_sweep_outcome *out)
{
    (void)ctx;
    (void)m;
    (void)frames;
    int n = sc->n_robots;
    const bool odd = sc->robots[1].priority == 3; /* ranks 2 and 3 of circle4: "13.." */
    out->arrived = n;
    out->atl_px = odd ? 500.0102f : 500.0049f;
    out->mtl_px = out->atl_px + 10.0f;
    out->makespan_s = odd ? 9.0007f : 9.0004f;
    out->min_clearance_px = 3.0049f;
    for (int i = 0; i < n; i++)
        out->len_px[i] = out->atl_px;
    out->steps = 100;
    return 0;
}

/* The merged summary is the unsharded one byte for byte even when the per-run values
 * have more digits than runs.csv keeps: both summarise the values as runs.csv has them. */
static void test_tb_sweep_merge_summary_from_csv_values(void **state)
{
    (void)state;
    static tb_scenario sc;
    char err[TB_ERR_MAX], dir[256], ref[300], mdir[300], sdir[2][300], path[400];
    assert_int_equal(tb_scenario_load("maps/circle4.json", &sc, err, sizeof err), 0);
    make_tmp(dir, sizeof dir, "rounding");
    snprintf(ref, sizeof ref, "%s/ref", dir);
    snprintf(mdir, sizeof mdir, "%s/merged", dir);
    tb_sweep_opts o = tb_sweep_opts_default();
    o.methods = 1u << TB_METHOD_NSPP;
    o.jobs = 1;
    o.out_dir = ref;
    o.quiet = true;
    o.pictures = false;
    assert_int_equal(tb_sweep_run(&sc, &o, rounding_runner, NULL), 0);
    const char *dirs[2];
    for (int i = 0; i < 2; i++) {
        snprintf(sdir[i], sizeof sdir[i], "%s/shard-%d", dir, i + 1);
        dirs[i] = sdir[i];
        o.out_dir = sdir[i];
        o.shard_index = i + 1;
        o.shard_count = 2;
        assert_int_equal(tb_sweep_run(&sc, &o, rounding_runner, NULL), 0);
    }
    tb_sweep_opts mo = tb_sweep_opts_default();
    mo.quiet = true;
    mo.pictures = false;
    mo.out_dir = mdir;
    assert_int_equal(tb_sweep_merge(&sc, &mo, dirs, 2), 0);
    assert_same_file(ref, mdir, "runs.csv");
    assert_same_file(ref, mdir, "summary.json");
    snprintf(path, sizeof path, "%s/summary.json", ref);
    char *sum = slurp(path);
    assert_non_null(sum);
    assert_non_null(strstr(sum, "\"atl_px\":{\"min\":500.00,\"mean\":500.00,\"max\":500.01}"));
    free(sum);
}

/* tools/sweep-parallel.sh on this machine (GNU parallel, the built testbed): 3 shards of
 * circle4 x every method merge into the unsharded runs.csv and summary.json byte for
 * byte, once through an --sshloginfile naming only this machine (":"); a shard whose
 * testbed fails is named by the merge (exit 2) and --only reruns it. */
static int sh(const char *fmt, ...)
{
    char cmd[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(cmd, sizeof cmd, fmt, ap);
    va_end(ap);
    int st = system(cmd);
    return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

static void test_tb_sweep_parallel_script_local(void **state)
{
    (void)state;
    char dir[256], ref[300], out[300], log[300];
    assert_int_equal(access("build/testbed", X_OK), 0); /* make testbed */
    assert_int_equal(sh("command -v parallel >/dev/null"), 0); /* Debian: parallel */
    make_tmp(dir, sizeof dir, "parallel");
    snprintf(ref, sizeof ref, "%s/ref", dir);
    snprintf(out, sizeof out, "%s/p", dir);
    snprintf(log, sizeof log, "%s/log", dir);
    assert_int_equal(sh("mkdir -p '%s' && printf '# this machine\\n:\\n' >'%s/hosts'", dir, dir), 0);
    assert_int_equal(sh("build/testbed maps/circle4.json --sweep --method all --jobs 2 --no-pictures "
                        "--quiet --out '%s'", ref), 0);
    assert_int_equal(sh("tools/sweep-parallel.sh --map maps/circle4.json --methods all --shards 3 "
                        "--no-pictures --sshloginfile '%s/hosts' --out '%s' >'%s' 2>&1",
                        dir, out, log), 0);
    char merged[400];
    snprintf(merged, sizeof merged, "%s/merged", out);
    assert_same_file(ref, merged, "runs.csv");
    assert_same_file(ref, merged, "runs.jsonl");
    assert_same_file(ref, merged, "summary.json");
    /* A testbed that fails on shard 2/3 (ranks 2..3). */
    assert_int_equal(sh("printf '#!/bin/sh\\ncase \" $* \" in *\" --shard 2/3 \"*) exit 3;; esac\\n"
                        "exec build/testbed \"$@\"\\n' >'%s/flaky' && chmod +x '%s/flaky'", dir, dir),
                     0);
    assert_int_equal(sh("rm -rf '%s/merged'; tools/sweep-parallel.sh --map maps/circle4.json "
                        "--methods all --shards 3 --no-pictures --testbed '%s/flaky' --out '%s' "
                        ">'%s' 2>&1", out, dir, out, log), 2);
    char *msg = slurp(log);
    assert_non_null(msg);
    assert_non_null(strstr(msg, "1 shard job(s) failed"));
    char want[160];
    snprintf(want, sizeof want, "sweep: shard 2/3 (ranks 2..3): %d of %d runs missing;", 2 * TB_METHOD_COUNT,
             2 * TB_METHOD_COUNT);
    assert_non_null(strstr(msg, want));
    assert_null(strstr(msg, "shard 1/3 ("));
    free(msg);
    assert_int_not_equal(sh("test -e '%s/merged'", out), 0);
    /* --only with other options is refused; with the same ones it reruns shard 2. */
    assert_int_equal(sh("tools/sweep-parallel.sh --map maps/circle4.json --methods nspp --shards 3 "
                        "--only 2 --out '%s' >'%s' 2>&1", out, log), 2);
    assert_int_equal(sh("tools/sweep-parallel.sh --map maps/circle4.json --methods all --shards 3 "
                        "--no-pictures --only 2 --out '%s' >'%s' 2>&1", out, log), 0);
    assert_same_file(ref, merged, "runs.csv");
    assert_same_file(ref, merged, "summary.json");
}

/* Issue 18, item 1: `--sweep --method all` on 21 robots computed 20! x 4 runs in a long,
 * which overflowed, and calloc'd one element that the job loop wrote past (exit 139);
 * a huge --samples did the same. The run count is now checked before it is multiplied,
 * --samples is required from 16 robots on, and nothing is created on a refusal. */
static void test_tb_sweep_regress_run_count_overflow(void **state)
{
    (void)state;
    static tb_scenario sc21, sc32, sc16;
    char err[TB_ERR_MAX], dir[256];
    struct stat st;
    assert_int_equal(tb_scenario_load("tests/data/sweep_circle21.json", &sc21, err, sizeof err), 0);
    assert_int_equal(tb_scenario_load("maps/circle32.json", &sc32, err, sizeof err), 0);
    assert_int_equal(tb_scenario_load("maps/circle16.json", &sc16, err, sizeof err), 0);
    make_tmp(dir, sizeof dir, "overflow");
    tb_sweep_opts o = tb_sweep_opts_default();
    o.methods = (1u << TB_METHOD_COUNT) - 1u;
    o.quiet = true;
    o.pictures = false;
    o.out_dir = dir;
    assert_int_equal(tb_sweep_run(&sc21, &o, kinematic_runner, NULL), 2);
    assert_int_not_equal(stat(dir, &st), 0);
    o.methods = 1u << TB_METHOD_NSPP;
    assert_int_equal(tb_sweep_run(&sc16, &o, kinematic_runner, NULL), 2); /* 15! without --samples */
    assert_int_not_equal(stat(dir, &st), 0);
    o.methods = (1u << TB_METHOD_COUNT) - 1u;
    o.samples = LONG_MAX;
    assert_int_equal(tb_sweep_run(&sc32, &o, kinematic_runner, NULL), 2);
    assert_int_not_equal(stat(dir, &st), 0);
    /* The limit itself: the most configurations whose runs fit TB_SWEEP_MAX_RUNS plan;
     * one configuration more does not. */
    tb_sweep_plan *p = malloc(sizeof *p);
    assert_non_null(p);
    o.samples = TB_SWEEP_MAX_RUNS / TB_METHOD_COUNT;
    assert_int_equal(tb_sweep_plan_make(&sc32, &o, p, err, sizeof err), 0);
    assert_true(p->n_runs == (int64_t)o.samples * TB_METHOD_COUNT);
    assert_true(p->n_runs <= TB_SWEEP_MAX_RUNS && p->n_runs + TB_METHOD_COUNT > TB_SWEEP_MAX_RUNS);
    assert_int_equal(p->n_ms, TB_METHOD_COUNT);
    o.samples++;
    assert_int_equal(tb_sweep_plan_make(&sc32, &o, p, err, sizeof err), 2);
    assert_non_null(strstr(err, "more than TB_SWEEP_MAX_RUNS"));
    assert_null(strchr(err, '\n'));
    /* Sharded, the same sample fits. */
    o.shard_index = 2;
    o.shard_count = 2;
    assert_int_equal(tb_sweep_plan_make(&sc32, &o, p, err, sizeof err), 0);
    assert_true(p->n_runs <= TB_SWEEP_MAX_RUNS && p->end - p->begin == (o.samples + 1) / 2);
    /* 21 and 16 robots with --samples run. */
    o.shard_index = o.shard_count = 1;
    o.samples = 3;
    assert_int_equal(tb_sweep_plan_make(&sc21, &o, p, err, sizeof err), 0);
    assert_int_equal(p->n_runs, 3 * TB_METHOD_COUNT);
    assert_int_equal(tb_sweep_plan_make(&sc16, &o, p, err, sizeof err), 0);
    free(p);
}

/* Issue 18, item 2: the default output directory came from the scenario's name
 * unchecked ("/../../../../var/x/ESCAPED" wrote there; "" wrote into build/sweep/). */
static void test_tb_sweep_regress_out_dir_stays_below_build_sweep(void **state)
{
    (void)state;
    static const struct { const char *name, *dir; } C[] = {
        {"circle4", "build/sweep/circle4"},
        {"/../../../../../../../../var/x/ESCAPED", "build/sweep/_.._.._.._.._.._.._.._.._var_x_ESCAPED"},
        {"..", "build/sweep/_."},
        {".", "build/sweep/_"},
        {".hidden", "build/sweep/_hidden"},
        {"a b\\c", "build/sweep/a_b_c"},
        {"fig-12_b.v2", "build/sweep/fig-12_b.v2"},
        {"\xc3\xa9t\xc3\xa9", "build/sweep/__t__"},
    };
    char dir[128];
    for (size_t i = 0; i < sizeof C / sizeof C[0]; i++) {
        assert_int_equal(tb_sweep_default_dir(C[i].name, dir, sizeof dir), 0);
        assert_string_equal(dir, C[i].dir);
        assert_null(strchr(dir + strlen("build/sweep/"), '/'));
    }
    assert_int_equal(tb_sweep_default_dir("", dir, sizeof dir), -1);
    assert_int_equal(tb_sweep_default_dir("circle4", dir, 12), -1);
    /* A real sweep with such a name, from an empty working directory: everything lands in
     * build/sweep/<sanitised>/ there, nothing beside it. */
    static tb_scenario sc;
    char err[TB_ERR_MAX], cwd[512], work[256], path[700];
    assert_int_equal(tb_scenario_load("maps/circle4.json", &sc, err, sizeof err), 0);
    snprintf(sc.name, sizeof sc.name, "%s", "/../../../ESCAPED");
    make_tmp(work, sizeof work, "escape");
    assert_int_equal(mkdir(work, 0777), 0);
    assert_non_null(getcwd(cwd, sizeof cwd));
    assert_int_equal(chdir(work), 0);
    tb_sweep_opts o = quiet_opts(1u << TB_METHOD_ROA, NULL);
    const int rc = tb_sweep_run(&sc, &o, kinematic_runner, NULL);
    assert_int_equal(chdir(cwd), 0);
    assert_int_equal(rc, 0);
    snprintf(path, sizeof path, "%s/build/sweep/_.._.._.._ESCAPED/runs.csv", work);
    assert_int_equal(access(path, R_OK), 0);
    snprintf(path, sizeof path, "/tmp/ESCAPED");
    assert_int_not_equal(access(path, F_OK), 0);
    /* A name with JSON's special characters still gives a summary.json that parses. */
    char qdir[300];
    snprintf(qdir, sizeof qdir, "%s/quoted", work);
    snprintf(sc.name, sizeof sc.name, "%s", "a\"b\\c");
    o.out_dir = qdir;
    assert_int_equal(tb_sweep_run(&sc, &o, kinematic_runner, NULL), 0);
    snprintf(path, sizeof path, "%s/summary.json", qdir);
    char *js = slurp(path);
    assert_non_null(js);
    cJSON *root = cJSON_Parse(js);
    assert_non_null(root);
    assert_string_equal(cJSON_GetObjectItem(root, "scenario")->valuestring, "a\"b\\c");
    cJSON_Delete(root);
    free(js);
    o.out_dir = NULL;
    /* Refusals: no usable name, an --out over the limit; nothing created. */
    tb_sweep_plan *p = malloc(sizeof *p);
    assert_non_null(p);
    sc.name[0] = '\0';
    assert_int_equal(tb_sweep_plan_make(&sc, &o, p, err, sizeof err), 2);
    assert_non_null(strstr(err, "give --out DIR"));
    static char longdir[TB_SWEEP_OUT_MAX + 2];
    memset(longdir, 'x', sizeof longdir - 1);
    o.out_dir = longdir;
    assert_int_equal(tb_sweep_run(&sc, &o, kinematic_runner, NULL), 2);
    longdir[TB_SWEEP_OUT_MAX] = '\0'; /* exactly the limit: accepted */
    assert_int_equal(tb_sweep_plan_make(&sc, &o, p, err, sizeof err), 0);
    assert_string_equal(p->dir, longdir);
    free(p);
}

/* Issue 18, item 5: the merge took corrupt rows (a line starting with NUL skipped, an
 * empty rank read as 0, nan/inf/1e40 and absurd counts kept, a directory read as an
 * empty file, zero rows "merged" with exit 0). Each is now an exit 2 with file:line. */
static int read_text(const tb_scenario *sc, const char *text, size_t len, char *err, size_t n)
{
    FILE *f = fmemopen((void *)text, len, "r");
    assert_non_null(f);
    tb_sweep_opts o = tb_sweep_opts_default();
    tb_sweep_outcome *rows = NULL;
    long n_rows = 0, cap = 0;
    err[0] = '\0';
    const int rc = tb_sweep_read_runs(sc, &o, f, "x/runs.csv", &rows, &n_rows, &cap, err, n);
    fclose(f);
    free(rows);
    return rc;
}

static void test_tb_sweep_regress_merge_rejects_bad_rows(void **state)
{
    (void)state;
    static tb_scenario sc;
    char err[TB_ERR_MAX], dir[256], path[400];
    assert_int_equal(tb_scenario_load("maps/circle4.json", &sc, err, sizeof err), 0);
    make_tmp(dir, sizeof dir, "badrows");
    tb_sweep_opts o = quiet_opts(1u << TB_METHOD_ROA, dir);
    fake_ctx ctx = {4}; /* rank 4's worker dies: a row with status -1000 and nan lengths */
    assert_int_equal(tb_sweep_run(&sc, &o, kinematic_runner, &ctx), 0);
    snprintf(path, sizeof path, "%s/runs.csv", dir);
    char *csv = slurp(path);
    assert_non_null(csv);
    assert_int_equal(read_text(&sc, csv, strlen(csv), err, sizeof err), 0); /* as written */
    assert_non_null(strstr(csv, ",-1000,0,4,nan,nan,"));
    const char *row2 = strchr(csv, '\n') + 1; /* "roa,1243,1,0,4,4,ATL,..." */
    const size_t head = (size_t)(row2 - csv);
    /* Replace row 2 (file line 2) by a corrupt one; expect the message. */
    static const struct { const char *row, *expect; } B[] = {
        {"roa,1234,,0,4,4,1.0,1.0,1.0,0,0,1.0,10,1.0,1.0,1.0,1.0", ":2: rank: expected an integer in 0 ... 5"},
        {"roa,1234,+0,0,4,4,1.0,1.0,1.0,0,0,1.0,10,1.0,1.0,1.0,1.0", ":2: rank: expected an integer"},
        {"roa,1234,0 ,0,4,4,1.0,1.0,1.0,0,0,1.0,10,1.0,1.0,1.0,1.0", ":2: rank: expected an integer"},
        {"roa,1234,6,0,4,4,1.0,1.0,1.0,0,0,1.0,10,1.0,1.0,1.0,1.0", ":2: rank: expected an integer in 0 ... 5"},
        {"roa,1243,0,0,4,4,1.0,1.0,1.0,0,0,1.0,10,1.0,1.0,1.0,1.0", ":2: configuration \"1243\" is not the one rank 0"},
        {"roa,1234,0,0,4,4,nan,1.0,1.0,0,0,1.0,10,1.0,1.0,1.0,1.0", ":2: atl_px: expected a number in 0 ... 1e+11, got \"nan\""},
        {"roa,1234,0,0,4,4,inf,1.0,1.0,0,0,1.0,10,1.0,1.0,1.0,1.0", ":2: atl_px: expected a number in 0 ... 1e+11"},
        {"roa,1234,0,0,4,4,1e40,1.0,1.0,0,0,1.0,10,1.0,1.0,1.0,1.0", ":2: atl_px: expected a number in 0 ... 1e+11, got \"1e40\""},
        {"roa,1234,0,0,4,4,1.0,1.0,1.0,0,0,1.0,10,1.0,1.0,1.0,1e39", ":2: len_4: expected a number in 0 ... 1e+11"},
        {"roa,1234,0,0,4,4,1.0,-1.0,1.0,0,0,1.0,10,1.0,1.0,1.0,1.0", ":2: mtl_px: expected a number in 0 ... 1e+11"},
        {"roa,1234,0,0,4,4,1.0,200000000000.00,1.0,0,0,1.0,10,1.0,1.0,1.0,1.0", ":2: mtl_px: expected a number in 0"},
        {"roa,1234,0,0,4,4,1.0,1.0,-0.5,0,0,1.0,10,1.0,1.0,1.0,1.0", ":2: makespan_s: expected a finite number >= 0"},
        {"roa,1234,0,0,999,4,1.0,1.0,1.0,0,0,1.0,10,1.0,1.0,1.0,1.0", ":2: arrived: expected an integer in 0 ... 4"},
        {"roa,1234,0,0,4,5,1.0,1.0,1.0,0,0,1.0,10,1.0,1.0,1.0,1.0", ":2: robots: expected an integer in 0 ... 4"},
        {"roa,1234,0,0,3,3,1.0,1.0,1.0,0,0,1.0,10,1.0,1.0,1.0,1.0", ":2: robots: expected 4"},
        {"roa,1234,0,0,4,4,1.0,1.0,1.0,-1,0,1.0,10,1.0,1.0,1.0,1.0", ":2: robot_robot: expected an integer in 0"},
        {"roa,1234,0,0,4,4,1.0,1.0,1.0,0,99999999999,1.0,10,1.0,1.0,1.0,1.0", ":2: robot_obstacle: expected an integer"},
        {"roa,1234,0,0,4,4,1.0,1.0,1.0,0,0,1.0,1e9,1.0,1.0,1.0,1.0", ":2: steps: expected an integer"},
        {"roa,1234,0,x,4,4,1.0,1.0,1.0,0,0,1.0,10,1.0,1.0,1.0,1.0", ":2: status: expected an integer"},
        {"roa,1234,0,0,4,4,0x1p3,1.0,1.0,0,0,1.0,10,1.0,1.0,1.0,1.0", ":2: atl_px: expected a number in 0"},
        {"roa,1234,0,0,4,4,1.0,1.0,1.0,0,0,1.0,10,1.0,1.0,1.0", ":2: expected 17 fields"},
        {"roa,1234,0,0,4,4,1.0,1.0,1.0,0,0,1.0,10,1.0,1.0,1.0,1.0,", ":2: expected 17 fields"},
        {"astar,1234,0,0,4,4,1.0,1.0,1.0,0,0,1.0,10,1.0,1.0,1.0,1.0", ":2: method: expected nspp"},
        {"", ":2: expected 17 fields"},
        {"method,config,rank,status,arrived,robots,atl_px,mtl_px,makespan_s,robot_robot,robot_obstacle,"
         "min_clearance_px,steps,len_1,len_2,len_3,len_4", ":2: method: expected nspp"},
    };
    size_t big = strlen(csv) + 512;
    char *text = malloc(big);
    assert_non_null(text);
    int bad = 0;
    for (size_t i = 0; i < sizeof B / sizeof B[0]; i++) {
        const char *rest = strchr(row2, '\n');
        const int len = snprintf(text, big, "%.*s%s%s", (int)head, csv, B[i].row, rest);
        const int rc = read_text(&sc, text, (size_t)len, err, sizeof err);
        if (rc != 2 || !strstr(err, "x/runs.csv") || !strstr(err, B[i].expect) || strchr(err, '\n')) {
            print_error("row [%s]: rc %d, got [%s], want [%s]\n", B[i].row, rc, err, B[i].expect);
            bad++;
        }
    }
    assert_int_equal(bad, 0);
    /* A NUL at the start of line 2 (fgets used to read it as an empty line). */
    memcpy(text, csv, strlen(csv) + 1);
    text[head] = '\0';
    assert_int_equal(read_text(&sc, text, strlen(csv), err, sizeof err), 2);
    assert_non_null(strstr(err, "x/runs.csv:2: a NUL byte"));
    /* A line over TB_SWEEP_LINE_MAX. */
    char *longl = malloc(TB_SWEEP_LINE_MAX + 16);
    assert_non_null(longl);
    memset(longl, '1', TB_SWEEP_LINE_MAX + 8);
    longl[TB_SWEEP_LINE_MAX + 8] = '\n';
    assert_int_equal(read_text(&sc, longl, TB_SWEEP_LINE_MAX + 9, err, sizeof err), 2);
    assert_non_null(strstr(err, "x/runs.csv:1: line of"));
    free(longl);
    /* Through tb_sweep_merge: a directory where runs.csv should be, an empty file (zero
     * rows), and one good shard to show the rest is unchanged. */
    char bad_dir[300], sub[400], empty[300], out[300];
    snprintf(bad_dir, sizeof bad_dir, "%s_isdir", dir);
    snprintf(sub, sizeof sub, "%s/runs.csv", bad_dir);
    mkdir(bad_dir, 0777);
    mkdir(sub, 0777);
    snprintf(empty, sizeof empty, "%s_empty", dir);
    mkdir(empty, 0777);
    snprintf(sub, sizeof sub, "%s/runs.csv", empty);
    FILE *f = fopen(sub, "w");
    assert_non_null(f);
    fclose(f);
    snprintf(out, sizeof out, "%s_out", dir);
    tb_sweep_opts mo = tb_sweep_opts_default();
    mo.quiet = true;
    mo.pictures = false;
    mo.out_dir = out;
    const char *d1[1] = {bad_dir}, *d2[1] = {empty}, *d3[1] = {dir};
    struct stat st;
    assert_int_equal(tb_sweep_merge(&sc, &mo, d1, 1), 2);
    assert_int_equal(tb_sweep_merge(&sc, &mo, d2, 1), 2);
    assert_int_not_equal(stat(out, &st), 0); /* refused merges write nothing */
    mo.methods = 1u << TB_METHOD_NSPP; /* the shard holds only roa: no runs left */
    assert_int_equal(tb_sweep_merge(&sc, &mo, d3, 1), 2);
    assert_int_not_equal(stat(out, &st), 0);
    mo.methods = 0;
    assert_int_equal(tb_sweep_merge(&sc, &mo, d3, 1), 0);
    snprintf(path, sizeof path, "%s/runs.csv", out);
    char *merged = slurp(path);
    assert_non_null(merged);
    assert_string_equal(merged, csv);
    free(merged);
    /* The extremes a row may hold (lengths 0 and TB_SWEEP_LEN_MAX_PX; every ATL equal)
     * merge and plot (under the sanitizers: no float-to-int overflow in the scales). */
    static const char *const names[6] = {"1234", "1243", "1324", "1342", "1423", "1432"};
    for (int pass = 0; pass < 2; pass++) {
        snprintf(sub, sizeof sub, "%s/runs.csv", empty);
        f = fopen(sub, "w");
        assert_non_null(f);
        for (int k = 0; k < 6; k++) {
            const char *v = pass == 0 ? (k % 2 ? "100000000000.00" : "0.00") : "5.00";
            fprintf(f, "roa,%s,%d,0,4,4,%s,%s,1.0,0,0,1.0,10,%s,0.00,0.00,%s\n", names[k], k, v, v, v, v);
        }
        fclose(f);
        assert_int_equal(tb_sweep_merge(&sc, &mo, d2, 1), 0);
    }
    free(text);
    free(csv);
}

/* Real sweeps through tb_run (Box2D physics): the six 4-robot configurations for every
 * method, and a seeded sample of 8-robot configurations for NSPP. Every run must run;
 * the methods in `strict` must have every robot arrive and no collision at all. */
static int csv_field_int(const char *line, int field)
{
    for (int f = 0; f < field && line; f++) {
        line = strchr(line, ',');
        if (line)
            line++;
    }
    return line ? atoi(line) : -1;
}

static void check_sweep_csv(const char *dir, int expect_rows, int n_robots, unsigned strict)
{
    char path[400];
    snprintf(path, sizeof path, "%s/runs.csv", dir);
    char *csv = slurp(path);
    assert_non_null(csv);
    assert_int_equal(count_lines(csv), 1 + expect_rows);
    int rows = 0;
    for (char *line = strchr(csv, '\n'); line && line[1]; line = strchr(line + 1, '\n')) {
        const char *l = line + 1;
        rows++;
        assert_int_equal(csv_field_int(l, 3), 0); /* status: the run ran */
        tb_method m;
        char name[8] = {0};
        for (int c = 0; c < 7 && l[c] && l[c] != ','; c++)
            name[c] = l[c];
        assert_int_equal(tb_method_parse(name, &m), 0);
        if (strict & (1u << m)) {
            assert_int_equal(csv_field_int(l, 4), n_robots);   /* arrived */
            assert_int_equal(csv_field_int(l, 9), 0);          /* robot-robot collisions */
            assert_int_equal(csv_field_int(l, 10), 0);         /* robot-obstacle */
        }
    }
    assert_int_equal(rows, expect_rows);
    free(csv);
}

static void test_tb_sweep_tb_run_four_robots_every_method(void **state)
{
    (void)state;
    static tb_scenario sc;
    char err[TB_ERR_MAX], dir[256];
    assert_int_equal(tb_scenario_load("maps/circle4.json", &sc, err, sizeof err), 0);
    make_tmp(dir, sizeof dir, "run4");
    tb_sweep_opts o = tb_sweep_opts_default();
    o.methods = (1u << TB_METHOD_COUNT) - 1u;
    o.jobs = 2;
    o.out_dir = dir;
    o.quiet = true;
    o.pictures = false;
    o.steps = 2500;
    assert_int_equal(tb_sweep_main(&sc, &o), 0);
    /* Measured on Box2D: every method arrives without collision on four robots. */
    check_sweep_csv(dir, 6 * TB_METHOD_COUNT, 4, (1u << TB_METHOD_COUNT) - 1u);
}

static void test_tb_sweep_tb_run_eight_robot_sample(void **state)
{
    (void)state;
    static tb_scenario sc;
    char err[TB_ERR_MAX], dir[256];
    assert_int_equal(tb_scenario_load("maps/circle8.json", &sc, err, sizeof err), 0);
    make_tmp(dir, sizeof dir, "run8");
    tb_sweep_opts o = quiet_opts(1u << TB_METHOD_NSPP, dir);
    o.samples = TB_SWEEP_SAMPLES8;
    o.seed = 2021;
    assert_int_equal(tb_sweep_main(&sc, &o), 0);
    check_sweep_csv(dir, TB_SWEEP_SAMPLES8, 8, 1u << TB_METHOD_NSPP);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tb_sweep_counts),
        cmocka_unit_test(test_tb_sweep_full_list_lexicographic),
        cmocka_unit_test(test_tb_sweep_names_parse),
        cmocka_unit_test(test_tb_sweep_shards_partition),
        cmocka_unit_test(test_tb_sweep_samples_seeded),
        cmocka_unit_test(test_tb_sweep_apply_paper_naming),
        cmocka_unit_test(test_tb_sweep_engine_kinematic_all_methods),
        cmocka_unit_test(test_tb_sweep_engine_survives_worker_crash),
        cmocka_unit_test(test_tb_sweep_bad_options),
        cmocka_unit_test(test_tb_sweep_plot_primitives),
        cmocka_unit_test(test_tb_sweep_merge_shards),
        cmocka_unit_test(test_tb_sweep_shard_from_env),
        cmocka_unit_test(test_tb_sweep_cli_shard_from_env),
        cmocka_unit_test(test_tb_sweep_merge_names_missing_shards),
        cmocka_unit_test(test_tb_sweep_merge_summary_from_csv_values),
        cmocka_unit_test(test_tb_sweep_parallel_script_local),
        cmocka_unit_test(test_tb_sweep_regress_run_count_overflow),
        cmocka_unit_test(test_tb_sweep_regress_out_dir_stays_below_build_sweep),
        cmocka_unit_test(test_tb_sweep_regress_merge_rejects_bad_rows),
        cmocka_unit_test(test_tb_sweep_tb_run_four_robots_every_method),
        cmocka_unit_test(test_tb_sweep_tb_run_eight_robot_sample),
    };
    int rc = cmocka_run_group_tests(tests, NULL, NULL);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf /tmp/tb_sweep_test_%d_*", (int)getpid());
    if (system(cmd) != 0)
        fprintf(stderr, "could not remove the test directories\n");
    return rc;
}
