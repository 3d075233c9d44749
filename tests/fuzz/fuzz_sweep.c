/* libFuzzer target: the sweep's configuration code (testbed/sweep_config.c and
 * sweep_opts.c) on arbitrary numbers and strings: --shard and --method parsing,
 * configuration names, the rank <-> configuration maps, shard ranges, the default
 * output directory and the sweep plan
 * (tb_sweep_plan_make: run counts, --samples, output paths), without running a sweep.
 * Oracles: parsed values are in range; a configuration is a permutation with robot 1
 * first whose name parses back to it; the full list's rank inverts unrank; shards are
 * contiguous and cover the list; an accepted plan has n_runs = ranks x methods <=
 * TB_SWEEP_MAX_RUNS and an output directory that is --out itself or one sanitised
 * directory below build/sweep/; a refusal is status 2 with one line. */
#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenario.h"
#include "sweep.h"

static tb_scenario sc;
static tb_sweep_plan plan;

static void fail(const char *what, const char *detail)
{
    fprintf(stderr, "fuzz oracle: %s: %s\n", what, detail ? detail : "");
    abort();
}

typedef struct reader {
    const uint8_t *p;
    size_t n;
} reader;

static uint64_t take(reader *r, int bytes)
{
    uint64_t v = 0;
    for (int k = 0; k < bytes && r->n; k++, r->p++, r->n--)
        v = v << 8 | *r->p;
    return v;
}

/* The next NUL-terminated string of the input (at most max - 1 bytes) into buf. */
static const char *take_str(reader *r, char *buf, size_t max)
{
    size_t k = 0;
    while (r->n && *r->p && k + 1 < max) {
        buf[k++] = (char)*r->p;
        r->p++, r->n--;
    }
    if (r->n && !*r->p)
        r->p++, r->n--;
    buf[k] = '\0';
    return buf;
}

static void check_cfg(int n, const int *cfg)
{
    bool seen[NSPP_MAX_ROBOTS + 1] = {false};
    if (cfg[0] != 1)
        fail("configuration", "robot 1 not at P1");
    for (int p = 0; p < n; p++) {
        if (cfg[p] < 1 || cfg[p] > n || seen[cfg[p]])
            fail("configuration", "not a permutation");
        seen[cfg[p]] = true;
    }
    char name[TB_SWEEP_NAME_MAX];
    int back[NSPP_MAX_ROBOTS];
    tb_sweep_config_name(n, cfg, name);
    if (tb_sweep_config_parse(name, n, back) != 0 || memcmp(back, cfg, sizeof(int) * (size_t)n) != 0)
        fail("configuration name does not parse back", name);
}

static void one_line(const char *err)
{
    if (!err[0] || strchr(err, '\n'))
        fail("refusal is not one line", err);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    reader r = {data, size};
    const int n = 2 + (int)(take(&r, 1) % (NSPP_MAX_ROBOTS - 1));
    const unsigned sel = (unsigned)take(&r, 1);
    int64_t samples = (int64_t)take(&r, 8);
    if (sel & 1)
        samples &= 0xffff; /* small samples are the common case */
    if (sel & 2)
        samples = 0;
    const uint64_t seed = take(&r, 8);
    const uint64_t kk = take(&r, 8);
    const unsigned methods = (unsigned)take(&r, 1);
    const int shards = 1 + (int)(take(&r, 2) % 1000);
    const int shard = 1 + (int)(take(&r, 2) % (uint64_t)shards);
    char s_shard[64], s_methods[64], s_name[TB_NAME_MAX], s_out[TB_SWEEP_OUT_MAX + 8], s_cfg[2 * TB_SWEEP_NAME_MAX];
    take_str(&r, s_shard, sizeof s_shard);
    take_str(&r, s_methods, sizeof s_methods);
    take_str(&r, s_name, sizeof s_name);
    take_str(&r, s_out, sizeof s_out);
    take_str(&r, s_cfg, sizeof s_cfg);

    /* Option parsers. */
    int si, sn;
    if (tb_sweep_parse_shard(s_shard, &si, &sn) == 0 && !(si >= 1 && si <= sn))
        fail("--shard accepted out of range", s_shard);
    unsigned mask;
    if (tb_sweep_parse_methods(s_methods, &mask) == 0 && (mask == 0 || mask >> TB_METHOD_COUNT))
        fail("--method mask", s_methods);
    int cfg[NSPP_MAX_ROBOTS];
    if (tb_sweep_config_parse(s_cfg, n, cfg) == 0) {
        check_cfg(n, cfg);
        char name[TB_SWEEP_NAME_MAX];
        if (strcmp(tb_sweep_config_name(n, cfg, name), s_cfg) != 0)
            fail("a configuration name that is not canonical was accepted", s_cfg);
        if (n <= 21) {
            int again[NSPP_MAX_ROBOTS];
            const int64_t rank = tb_sweep_rank(n, cfg);
            if (rank < 0 || rank >= tb_sweep_full_count(n))
                fail("rank out of the list", s_cfg);
            tb_sweep_config(n, 0, seed, rank, again);
            if (memcmp(again, cfg, sizeof(int) * (size_t)n) != 0)
                fail("unrank(rank(cfg)) != cfg", s_cfg);
        }
    }

    /* Configuration of a rank, and shards of the list. */
    const long lsamples = samples < 0 ? -(long)(samples & 0xffff) : (long)samples;
    const int64_t count = tb_sweep_count(n, lsamples > 0 ? lsamples : 0);
    if (count > 0) {
        const int64_t k = (int64_t)(kk % (uint64_t)count);
        tb_sweep_config(n, lsamples > 0 ? lsamples : 0, seed, k, cfg);
        check_cfg(n, cfg);
        const int64_t full = tb_sweep_full_count(n);
        if (full > 0 && (lsamples <= 0 || lsamples >= full) && tb_sweep_rank(n, cfg) != k)
            fail("rank(config(k)) != k", NULL);
        int64_t b0, e0, b1, e1;
        tb_sweep_shard_range(count, shard, shards, &b0, &e0);
        if (b0 < 0 || e0 < b0 || e0 > count)
            fail("shard range outside the list", NULL);
        if (shard < shards) {
            tb_sweep_shard_range(count, shard + 1, shards, &b1, &e1);
            if (b1 != e0)
                fail("shards not contiguous", NULL);
        }
        if (shard == 1 && b0 != 0)
            fail("shard 1 does not start at 0", NULL);
        if (shard == shards && e0 != count)
            fail("the last shard does not end the list", NULL);
    }

    /* Default directory. */
    char dir[TB_NAME_MAX + 16];
    if (tb_sweep_default_dir(s_name, dir, sizeof dir) == 0) {
        const char *leaf = dir + strlen("build/sweep/");
        if (strncmp(dir, "build/sweep/", 12) != 0 || !*leaf || strchr(leaf, '/') || leaf[0] == '.' ||
            strlen(leaf) != strlen(s_name))
            fail("default directory leaves build/sweep/", dir);
    } else if (s_name[0]) {
        fail("default directory refused for a non-empty name", s_name);
    }

    /* The plan, on a scenario of n robots (priorities possibly broken by the input). */
    memset(&sc, 0, sizeof sc);
    sc.n_robots = n;
    for (int i = 0; i < n; i++)
        sc.robots[i].priority = i + 1;
    if (sel & 4)
        sc.robots[n - 1].priority = 1 + (int)(seed % (uint64_t)(n + 1));
    snprintf(sc.name, sizeof sc.name, "%s", s_name);
    snprintf(sc.file, sizeof sc.file, "fuzz.json");
    sc.method = (tb_method)(methods % TB_METHOD_COUNT);
    tb_sweep_opts o = tb_sweep_opts_default();
    o.methods = (sel & 8) ? 0u : methods & ((1u << TB_METHOD_COUNT) - 1u);
    o.samples = lsamples;
    o.seed = seed;
    o.shard_index = (sel & 16) ? shard + shards : shard;
    o.shard_count = shards;
    o.out_dir = (sel & 32) ? s_out : NULL;
    char err[TB_SWEEP_OUT_MAX + 256];
    err[0] = '\0';
    const int rc = tb_sweep_plan_make(&sc, &o, &plan, err, sizeof err);
    if (rc == 2) {
        one_line(err);
        return 0;
    }
    if (rc != 0)
        fail("plan status", NULL);
    if (plan.n_ms < 1 || plan.n_runs < 0 || plan.n_runs > TB_SWEEP_MAX_RUNS ||
        plan.n_runs != (plan.end - plan.begin) * plan.n_ms)
        fail("plan run count", NULL);
    if (plan.count != tb_sweep_count(n, o.samples) || plan.begin < 0 || plan.end > plan.count)
        fail("plan ranks", NULL);
    if (n > TB_SWEEP_ENUM_MAX_ROBOTS && o.samples <= 0)
        fail("a list too long to enumerate was planned without --samples", NULL);
    if (o.out_dir) {
        if (strcmp(plan.dir, o.out_dir) != 0 || !*o.out_dir || strlen(o.out_dir) > TB_SWEEP_OUT_MAX)
            fail("plan directory is not --out", plan.dir);
    } else {
        const char *leaf = plan.dir + 12;
        if (strncmp(plan.dir, "build/sweep/", 12) != 0 || !*leaf || strchr(leaf, '/') || leaf[0] == '.')
            fail("plan directory leaves build/sweep/", plan.dir);
    }
    return 0;
}
