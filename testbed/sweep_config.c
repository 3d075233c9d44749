/* Sweep configurations: the list of robot orders (every one, or a seeded sample), their
 * names, ranks and shards, and a configuration applied to a scenario (see sweep.h). */
#include "sweep_int.h"

#include "scenario.h"

int64_t tb_sweep_full_count(int n)
{
    if (n < 1 || n > 21)
        return -1;
    int64_t f = 1;
    for (int k = 2; k < n; k++)
        f *= k;
    return f;
}

int64_t tb_sweep_count(int n, long samples)
{
    int64_t full = tb_sweep_full_count(n);
    if (samples > 0 && (full < 0 || (int64_t)samples < full))
        return samples;
    return full;
}

static uint64_t splitmix64(uint64_t *s)
{
    uint64_t z = (*s += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
}

static uint64_t gcd_u64(uint64_t a, uint64_t b)
{
    while (b) {
        uint64_t t = a % b;
        a = b;
        b = t;
    }
    return a;
}

/* k-th permutation (lexicographic) of robots 2..n behind robot 1. */
static void unrank(int n, int64_t k, int *cfg)
{
    int pool[NSPP_MAX_ROBOTS];
    int m = n - 1;
    for (int i = 0; i < m; i++)
        pool[i] = i + 2;
    cfg[0] = 1;
    for (int p = 1; p < n; p++) {
        int64_t f = tb_sweep_full_count(n - p); /* (n-p-1)! */
        int64_t idx = k / f;
        k %= f;
        cfg[p] = pool[idx];
        for (int i = (int)idx; i < m - 1; i++)
            pool[i] = pool[i + 1];
        m--;
    }
}

void tb_sweep_config(int n, long samples, uint64_t seed, int64_t k, int *cfg)
{
    int64_t full = tb_sweep_full_count(n);
    if (samples <= 0 || (full > 0 && (int64_t)samples >= full)) {
        unrank(n, k, cfg);
        return;
    }
    if (full > 0) {
        /* Distinct ranks without a list: r = (a k + b) mod full with gcd(a, full) = 1. */
        uint64_t s = seed;
        uint64_t a = splitmix64(&s) % (uint64_t)full;
        uint64_t b = splitmix64(&s) % (uint64_t)full;
        if (a == 0)
            a = 1;
        while (gcd_u64(a, (uint64_t)full) != 1)
            a = (a + 1) % (uint64_t)full ? (a + 1) % (uint64_t)full : 1;
        unsigned __int128 r = ((unsigned __int128)a * (uint64_t)k + b) % (uint64_t)full;
        unrank(n, (int64_t)r, cfg);
        return;
    }
    /* Too many to index (n > 21): Fisher-Yates from a stream seeded by (seed, k). */
    uint64_t s = seed ^ (0xD1B54A32D192ED03ull * (uint64_t)(k + 1));
    cfg[0] = 1;
    for (int p = 1; p < n; p++)
        cfg[p] = p + 1;
    for (int p = n - 1; p > 1; p--) {
        int q = 1 + (int)(splitmix64(&s) % (uint64_t)p); /* 1 .. p */
        int t = cfg[p];
        cfg[p] = cfg[q];
        cfg[q] = t;
    }
}

int64_t tb_sweep_rank(int n, const int *cfg)
{
    int used[NSPP_MAX_ROBOTS + 2] = {0};
    int64_t r = 0;
    for (int p = 1; p < n; p++) {
        int smaller = 0;
        for (int v = 2; v < cfg[p]; v++)
            if (!used[v])
                smaller++;
        r += smaller * tb_sweep_full_count(n - p);
        used[cfg[p]] = 1;
    }
    return r;
}

char *tb_sweep_config_name(int n, const int *cfg, char name[TB_SWEEP_NAME_MAX])
{
    size_t at = 0;
    name[0] = '\0';
    for (int p = 0; p < n; p++) {
        int w = snprintf(name + at, TB_SWEEP_NAME_MAX - at, (n > 9 && p > 0) ? "-%d" : "%d", cfg[p]);
        if (w < 0 || (size_t)w >= TB_SWEEP_NAME_MAX - at)
            break;
        at += (size_t)w;
    }
    return name;
}

int tb_sweep_config_parse(const char *name, int n, int *cfg)
{
    int seen[NSPP_MAX_ROBOTS + 2] = {0};
    if (n < 1 || n > NSPP_MAX_ROBOTS)
        return -1;
    const char *s = name;
    for (int p = 0; p < n; p++) {
        int v;
        if (n > 9) {
            /* One or two digits, no sign, space or leading zero: exactly the form
             * tb_sweep_config_name writes, so a name parses back to itself. */
            if (*s < '1' || *s > '9')
                return -1;
            v = *s++ - '0';
            if (*s >= '0' && *s <= '9')
                v = 10 * v + (*s++ - '0');
            if (p < n - 1) {
                if (*s != '-')
                    return -1;
                s++;
            }
        } else {
            if (*s < '1' || *s > '9')
                return -1;
            v = *s++ - '0';
        }
        if (v < 1 || v > n || seen[v])
            return -1;
        seen[v] = 1;
        cfg[p] = v;
    }
    return (*s == '\0' && cfg[0] == 1) ? 0 : -1;
}

void tb_sweep_shard_range(int64_t count, int index, int shards, int64_t *begin, int64_t *end)
{
    if (shards < 1)
        shards = 1;
    if (index < 1)
        index = 1;
    if (index > shards)
        index = shards;
    /* Contiguous slices whose sizes differ by at most one. */
    *begin = (int64_t)(((unsigned __int128)count * (unsigned)(index - 1)) / (unsigned)shards);
    *end = (int64_t)(((unsigned __int128)count * (unsigned)index) / (unsigned)shards);
}

int tb_sweep_apply(const tb_scenario *sc, const int *cfg, tb_scenario *out)
{
    int n = sc->n_robots;
    int seen[NSPP_MAX_ROBOTS] = {0};
    *out = *sc;
    for (int p = 0; p < n; p++) {
        int who = -1;
        for (int i = 0; i < n; i++)
            if (sc->robots[i].priority == cfg[p])
                who = i;
        if (who < 0 || seen[who])
            return -1;
        seen[who] = 1;
        out->robots[p] = sc->robots[who];
        out->robots[p].start = sc->robots[p].start;
        out->robots[p].goal = sc->robots[p].goal;
        out->robots[p].heading_deg = sc->robots[p].heading_deg;
    }
    return 0;
}

void tb_sweep_cfg_name_of(const tb_sweep_engine *e, int64_t rank, char *name)
{
    int cfg[NSPP_MAX_ROBOTS];
    tb_sweep_config(e->sc->n_robots, e->o->samples, e->o->seed, rank, cfg);
    tb_sweep_config_name(e->sc->n_robots, cfg, name);
}
