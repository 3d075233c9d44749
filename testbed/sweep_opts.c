/* Sweep options: the --shard, --shard-from-env and --method parsers and the plan, every
 * option checked against the scenario before anything is created (see sweep.h). */
#include "sweep_int.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>

#include "scenario.h"

tb_sweep_opts tb_sweep_opts_default(void)
{
    tb_sweep_opts o;
    memset(&o, 0, sizeof o);
    o.jobs = 0;
    o.shard_index = 1;
    o.shard_count = 1;
    o.seed = 2021u;
    o.pictures = true;
    return o;
}

int tb_sweep_parse_shard(const char *s, int *index, int *count)
{
    if (!s)
        return -1;
    char *end;
    long i = strtol(s, &end, 10);
    if (end == s || *end != '/')
        return -1;
    const char *t = end + 1;
    long n = strtol(t, &end, 10);
    if (end == t || *end != '\0' || n < 1 || i < 1 || i > n || n > 1000000)
        return -1;
    *index = (int)i;
    *count = (int)n;
    return 0;
}

/* A scheduler variable that must be a non-negative decimal integer. 1 (set, *v), 0
 * (unset or empty) or -1 (malformed; err says so). */
static int env_count(const char *name, long *v, char *err, size_t err_size)
{
    const char *s = getenv(name);
    if (!s || !*s)
        return 0;
    char *end;
    errno = 0;
    long x = strtol(s, &end, 10);
    if (errno || *end || x < 0 || x > 100000000) {
        snprintf(err, err_size, "%s=\"%s\": expected a non-negative integer", name, s);
        return -1;
    }
    *v = x;
    return 1;
}

int tb_sweep_shard_from_env(int *index, int *count, char *err, size_t err_size)
{
    long id = 0, n = 0, lo = 0, hi = 0;
    int has_id = env_count("SLURM_ARRAY_TASK_ID", &id, err, err_size);
    int has_n = env_count("SLURM_ARRAY_TASK_COUNT", &n, err, err_size);
    int has_lo = env_count("SLURM_ARRAY_TASK_MIN", &lo, err, err_size);
    int has_hi = env_count("SLURM_ARRAY_TASK_MAX", &hi, err, err_size);
    if (has_id < 0 || has_n < 0 || has_lo < 0 || has_hi < 0)
        return -1;
    const char *ns = getenv("NSPP_SHARD");
    int ni = 0, nn = 0;
    if (ns && *ns && tb_sweep_parse_shard(ns, &ni, &nn) != 0) {
        snprintf(err, err_size, "NSPP_SHARD=\"%s\": expected I/N with 1 <= I <= N", ns);
        return -1;
    }
    if (!has_id) {
        if (!ns || !*ns) {
            snprintf(err, err_size, "no shard in the environment: expected a Slurm job array "
                                    "(SLURM_ARRAY_TASK_ID, SLURM_ARRAY_TASK_COUNT) or NSPP_SHARD=I/N");
            return -1;
        }
        *index = ni;
        *count = nn;
        return 0;
    }
    if (!has_n || !has_lo) {
        snprintf(err, err_size, "SLURM_ARRAY_TASK_ID=%ld without SLURM_ARRAY_TASK_%s: expected "
                 "the variables of a Slurm job array", id, !has_n ? "COUNT" : "MIN");
        return -1;
    }
    if (has_hi && hi - lo + 1 != n) {
        snprintf(err, err_size, "SLURM_ARRAY_TASK_MIN=%ld, _MAX=%ld, _COUNT=%ld: the array "
                 "is not one contiguous range (a step or gaps); use --array=0-%ld or 1-%ld",
                 lo, hi, n, n - 1, n);
        return -1;
    }
    if (n < 1 || n > 1000000 || id < lo || id - lo >= n) {
        snprintf(err, err_size, "SLURM_ARRAY_TASK_ID=%ld, _MIN=%ld, _COUNT=%ld: expected "
                 "MIN <= ID < MIN + COUNT", id, lo, n);
        return -1;
    }
    const int i = (int)(id - lo + 1);
    if (ns && *ns && (ni != i || nn != (int)n)) {
        snprintf(err, err_size, "the Slurm array gives shard %d/%ld but NSPP_SHARD=%s: "
                 "unset one of them", i, n, ns);
        return -1;
    }
    *index = i;
    *count = (int)n;
    return 0;
}

int tb_sweep_parse_methods(const char *s, unsigned *mask)
{
    if (!s || !*s)
        return -1;
    if (strcmp(s, "all") == 0) {
        *mask = (1u << TB_METHOD_COUNT) - 1u;
        return 0;
    }
    unsigned m = 0;
    char buf[64];
    while (*s) {
        size_t k = strcspn(s, ",");
        if (k == 0 || k >= sizeof buf)
            return -1;
        memcpy(buf, s, k);
        buf[k] = '\0';
        tb_method mm;
        if (tb_method_parse(buf, &mm) != 0)
            return -1;
        m |= 1u << mm;
        s += k;
        if (*s == ',')
            s++;
    }
    *mask = m;
    return 0;
}

int tb_sweep_default_dir(const char *name, char *dir, size_t n)
{
    static const char base[] = "build/sweep/";
    const size_t len = strlen(name);
    if (len == 0 || n < sizeof base || len > n - sizeof base)
        return -1;
    memcpy(dir, base, sizeof base - 1);
    char *d = dir + sizeof base - 1;
    for (size_t i = 0; i < len; i++) {
        const unsigned char ch = (unsigned char)name[i];
        const bool keep = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
                          ch == '-' || ch == '_' || (ch == '.' && i > 0);
        d[i] = keep ? (char)ch : '_';
    }
    d[len] = '\0';
    return 0;
}

/* The output directory the user named: not empty, not longer than TB_SWEEP_OUT_MAX. */
int tb_sweep_plan_dir(const tb_scenario *sc, const char *out_dir, char *dir, size_t n, char *err,
                    size_t err_len)
{
    if (out_dir) {
        const size_t len = strlen(out_dir);
        if (len == 0 || len > TB_SWEEP_OUT_MAX || len >= n) {
            snprintf(err, err_len, "sweep: --out: expected a directory of 1 ... %d characters, got %zu",
                     TB_SWEEP_OUT_MAX, len);
            return 2;
        }
        memcpy(dir, out_dir, len + 1);
        return 0;
    }
    if (tb_sweep_default_dir(sc->name, dir, n) != 0) {
        snprintf(err, err_len, "sweep: %s: the scenario has no usable name for build/sweep/NAME; give --out DIR",
                 sc->file);
        return 2;
    }
    return 0;
}

int tb_sweep_plan_make(const tb_scenario *sc, const tb_sweep_opts *o, tb_sweep_plan *p, char *err,
                       size_t err_len)
{
    const int n = sc->n_robots;
    memset(p, 0, sizeof *p);
    if (n < 2 || n > NSPP_MAX_ROBOTS) {
        snprintf(err, err_len, "sweep: %s: needs 2 ... %d robots, has %d", sc->file, NSPP_MAX_ROBOTS, n);
        return 2;
    }
    for (int i = 0; i < n; i++) {
        bool found = false;
        for (int k = 0; k < n; k++)
            found |= sc->robots[k].priority == i + 1;
        if (!found) {
            snprintf(err, err_len, "sweep: %s: priorities must be 1 ... %d", sc->file, n);
            return 2;
        }
    }
    if (n > TB_SWEEP_ENUM_MAX_ROBOTS && o->samples <= 0) {
        snprintf(err, err_len,
                 "sweep: %s: %d robots have %s configurations, too many to run them all; use --samples S",
                 sc->file, n, n <= 21 ? "(n-1)! >= 1.3e12" : "more than 2^63");
        return 2;
    }
    if (o->samples < 0) {
        snprintf(err, err_len, "sweep: --samples: expected a positive integer, got %ld", o->samples);
        return 2;
    }
    if (o->shard_count < 1 || o->shard_index < 1 || o->shard_index > o->shard_count) {
        snprintf(err, err_len, "sweep: --shard: expected I/N with 1 <= I <= N, got %d/%d", o->shard_index,
                 o->shard_count);
        return 2;
    }
    const unsigned all = (1u << TB_METHOD_COUNT) - 1u;
    if ((o->methods & ~all) != 0 || (!o->methods && ((unsigned)sc->method >= TB_METHOD_COUNT))) {
        snprintf(err, err_len, "sweep: --method: unknown method bits 0x%x", o->methods);
        return 2;
    }
    const unsigned mask = o->methods ? o->methods : (1u << sc->method);
    for (int m = 0; m < TB_METHOD_COUNT; m++)
        if (mask & (1u << m))
            p->ms[p->n_ms++] = (tb_method)m;
    p->count = tb_sweep_count(n, o->samples);
    tb_sweep_shard_range(p->count, o->shard_index, o->shard_count, &p->begin, &p->end);
    /* (end - begin) * n_ms, compared before it is multiplied: it sizes two tables. */
    const int64_t ranks = p->end - p->begin;
    if (ranks > TB_SWEEP_MAX_RUNS / p->n_ms) {
        snprintf(err, err_len,
                 "sweep: %lld configuration%s x %d method%s in this shard, more than TB_SWEEP_MAX_RUNS (%ld) runs; "
                 "use fewer --samples or more --shard parts",
                 (long long)ranks, ranks == 1 ? "" : "s", p->n_ms, p->n_ms == 1 ? "" : "s", TB_SWEEP_MAX_RUNS);
        return 2;
    }
    p->n_runs = (long)ranks * p->n_ms;
    return tb_sweep_plan_dir(sc, o->out_dir, p->dir, sizeof p->dir, err, err_len);
}
