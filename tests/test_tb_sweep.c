/* Circle-benchmark sweeps (testbed/sweep.c): configuration list, naming, sharding,
 * applying a configuration to a scenario, the worker-process engine with a kinematic
 * runner (no physics), and real sweeps through tb_run (Box2D). */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "baselines.h"
#include "plot.h"
#include "scenario.h"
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

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *s = malloc((size_t)n + 1);
    if (s && fread(s, 1, (size_t)n, f) != (size_t)n) {
        free(s);
        s = NULL;
    }
    if (s)
        s[n] = '\0';
    fclose(f);
    return s;
}

static int count_lines(const char *s)
{
    int n = 0;
    for (; s && *s; s++)
        n += *s == '\n';
    return n;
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
    tb_sweep_opts o = tb_sweep_opts_default();
    o.methods = (1u << TB_METHOD_COUNT) - 1u;
    o.jobs = 2;
    o.out_dir = dir;
    o.quiet = true;
    o.pictures = false;
    o.steps = 3000;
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
    tb_sweep_opts o = tb_sweep_opts_default();
    o.methods = 1u << TB_METHOD_ROA;
    o.jobs = 2;
    o.out_dir = dir;
    o.quiet = true;
    o.pictures = false;
    o.steps = 3000;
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
    tb_sweep_opts o = tb_sweep_opts_default();
    o.methods = (1u << TB_METHOD_ROA) | (1u << TB_METHOD_ORCA);
    o.samples = 10;
    o.seed = 7;
    o.jobs = 2;
    o.out_dir = dir;
    o.quiet = true;
    o.pictures = false;
    o.steps = 3000;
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
    /* Refused: a shard twice, another seed, a missing directory. (Another sample count
     * with the same seed keeps ranks 0..9: only a warning says ranks are missing.) */
    const char *twice[2] = {sdir[0], sdir[0]};
    assert_int_equal(tb_sweep_merge(&sc, &mo, twice, 2), 2);
    mo.seed = 8;
    assert_int_equal(tb_sweep_merge(&sc, &mo, order, 3), 2);
    mo.seed = 7;
    const char *missing[1] = {"/nonexistent/tb_sweep_merge"};
    assert_int_equal(tb_sweep_merge(&sc, &mo, missing, 1), 3);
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
    tb_sweep_opts o = tb_sweep_opts_default();
    o.methods = 1u << TB_METHOD_NSPP;
    o.samples = TB_SWEEP_SAMPLES8;
    o.seed = 2021;
    o.jobs = 2;
    o.out_dir = dir;
    o.quiet = true;
    o.pictures = false;
    o.steps = 3000;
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
