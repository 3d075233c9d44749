/* Circle-benchmark sweeps (see sweep.h). */
#include "sweep.h"

#include <errno.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "plot.h"
#include "run.h"
#include "scenario.h"
#include "tis.h"

/* ---------------------------------------------------------------- options */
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

/* ---------------------------------------------------------------- configurations */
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

/* ---------------------------------------------------------------- the engine */
typedef struct job {
    int64_t rank;
    tb_method m;
} job;

typedef struct worker {
    pid_t pid;
    int cmd_fd, res_fd;
    long job; /* in flight, -1 idle */
} worker;

static int write_all(int fd, const void *p, size_t n)
{
    const char *c = p;
    while (n) {
        ssize_t w = write(fd, c, n);
        if (w < 0 && errno == EINTR)
            continue;
        if (w <= 0)
            return -1;
        c += w;
        n -= (size_t)w;
    }
    return 0;
}

static int read_all(int fd, void *p, size_t n)
{
    char *c = p;
    while (n) {
        ssize_t r = read(fd, c, n);
        if (r < 0 && errno == EINTR)
            continue;
        if (r <= 0)
            return -1;
        c += r;
        n -= (size_t)r;
    }
    return 0;
}

typedef struct engine {
    const tb_scenario *sc;
    const tb_sweep_opts *o;
    tb_sweep_runner run;
    void *ctx;
    const job *jobs;
    long n_jobs;
} engine;

/* Run one job in this process. */
static void do_job(const engine *e, const job *j, const char *frames, tb_sweep_outcome *out)
{
    int cfg[NSPP_MAX_ROBOTS];
    tb_scenario *sc = malloc(sizeof *sc);
    memset(out, 0, sizeof *out);
    out->rank = j->rank;
    out->method = (int)j->m;
    out->n = e->sc->n_robots;
    if (!sc) {
        out->status = -ENOMEM;
        return;
    }
    tb_sweep_config(e->sc->n_robots, e->o->samples, e->o->seed, j->rank, cfg);
    if (tb_sweep_apply(e->sc, cfg, sc) != 0) {
        out->status = -EINVAL;
        free(sc);
        return;
    }
    sc->method = j->m;
    if (e->o->steps > 0)
        sc->steps = e->o->steps;
    int rc = e->run(e->ctx, sc, j->m, frames, out);
    out->rank = j->rank;
    out->method = (int)j->m;
    out->n = e->sc->n_robots;
    if (rc != 0 && out->status == 0)
        out->status = rc;
    free(sc);
}

static void worker_loop(const engine *e, int cmd_fd, int res_fd)
{
    long idx;
    while (read_all(cmd_fd, &idx, sizeof idx) == 0 && idx >= 0) {
        tb_sweep_outcome out;
        do_job(e, &e->jobs[idx], NULL, &out);
        if (write_all(res_fd, &out, sizeof out) != 0)
            break;
    }
    _exit(0);
}

static int spawn(const engine *e, worker *w, worker *all, int n_all)
{
    int cmd[2], res[2];
    if (pipe(cmd) != 0)
        return -1;
    if (pipe(res) != 0) {
        close(cmd[0]);
        close(cmd[1]);
        return -1;
    }
    fflush(stdout);
    fflush(stderr);
    pid_t pid = fork();
    if (pid < 0)
        return -1;
    if (pid == 0) {
        close(cmd[1]);
        close(res[0]);
        for (int k = 0; k < n_all; k++) /* the siblings' pipes are not ours */
            if (&all[k] != w && all[k].pid > 0) {
                close(all[k].cmd_fd);
                close(all[k].res_fd);
            }
        worker_loop(e, cmd[0], res[1]);
    }
    close(cmd[0]);
    close(res[1]);
    w->pid = pid;
    w->cmd_fd = cmd[1];
    w->res_fd = res[0];
    w->job = -1;
    return 0;
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void fmt_dur(char *buf, size_t n, double s)
{
    if (s < 0 || s > 1e7)
        snprintf(buf, n, "?");
    else if (s >= 3600)
        snprintf(buf, n, "%dh%02dm", (int)(s / 3600), (int)(s / 60) % 60);
    else if (s >= 60)
        snprintf(buf, n, "%dm%02ds", (int)(s / 60), (int)s % 60);
    else
        snprintf(buf, n, "%.0fs", s);
}

/* Run every job on `jobs` workers; results[idx]. Returns 0 or -1 (system error). */
static int run_parallel(const engine *e, int jobs, tb_sweep_outcome *results)
{
    if (jobs < 1)
        jobs = 1;
    if (jobs > e->n_jobs)
        jobs = (int)(e->n_jobs > 0 ? e->n_jobs : 1);
    worker *w = calloc((size_t)jobs, sizeof *w);
    struct pollfd *pf = calloc((size_t)jobs, sizeof *pf);
    if (!w || !pf) {
        free(w);
        free(pf);
        return -1;
    }
    struct sigaction sa, old_sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = SIG_IGN;
    sigaction(SIGPIPE, &sa, &old_sa);
    int rc = 0;
    long next = 0, done = 0;
    for (int k = 0; k < jobs; k++)
        if (spawn(e, &w[k], w, jobs) != 0) {
            rc = -1;
            jobs = k;
            break;
        }
    bool tty = isatty(2) != 0;
    double t0 = now_s(), last = 0.0;
    for (int k = 0; k < jobs && next < e->n_jobs; k++) {
        w[k].job = next;
        if (write_all(w[k].cmd_fd, &next, sizeof next) == 0)
            next++;
        else
            w[k].job = -1;
    }
    while (done < e->n_jobs && jobs > 0) {
        for (int k = 0; k < jobs; k++) {
            pf[k].fd = w[k].res_fd;
            pf[k].events = POLLIN;
            pf[k].revents = 0;
        }
        if (poll(pf, (nfds_t)jobs, -1) < 0) {
            if (errno == EINTR)
                continue;
            rc = -1;
            break;
        }
        for (int k = 0; k < jobs; k++) {
            if (!(pf[k].revents & (POLLIN | POLLHUP | POLLERR)))
                continue;
            tb_sweep_outcome out;
            if (read_all(w[k].res_fd, &out, sizeof out) == 0) {
                if (w[k].job >= 0) {
                    results[w[k].job] = out;
                    done++;
                }
            } else {
                /* The worker died (a crash inside a run): record it, start another. */
                int st = 0;
                close(w[k].cmd_fd);
                close(w[k].res_fd);
                waitpid(w[k].pid, &st, 0);
                if (w[k].job >= 0) {
                    tb_sweep_outcome *r = &results[w[k].job];
                    memset(r, 0, sizeof *r);
                    r->rank = e->jobs[w[k].job].rank;
                    r->method = (int)e->jobs[w[k].job].m;
                    r->n = e->sc->n_robots;
                    r->status = WIFSIGNALED(st) ? -WTERMSIG(st) : -1000;
                    r->atl_px = r->mtl_px = NAN;
                    done++;
                }
                w[k].pid = 0;
                if (spawn(e, &w[k], w, jobs) != 0) {
                    rc = -1;
                    done = e->n_jobs;
                    break;
                }
            }
            w[k].job = -1;
            if (next < e->n_jobs) {
                w[k].job = next;
                if (write_all(w[k].cmd_fd, &next, sizeof next) == 0)
                    next++;
                else
                    w[k].job = -1;
            }
        }
        double t = now_s();
        if (tty && (t - last > 0.25 || done == e->n_jobs)) {
            last = t;
            double rate = (double)done / (t - t0 > 1e-6 ? t - t0 : 1e-6);
            char eta[32], el[32];
            fmt_dur(eta, sizeof eta, rate > 0 ? (double)(e->n_jobs - done) / rate : -1);
            fmt_dur(el, sizeof el, t - t0);
            fprintf(stderr, "\rsweep: %ld/%ld runs  %.1f runs/s  elapsed %s  ETA %s   ", done,
                    e->n_jobs, rate, el, eta);
        }
    }
    if (tty)
        fprintf(stderr, "\n");
    long stop = -1;
    for (int k = 0; k < jobs; k++) {
        if (w[k].pid <= 0)
            continue;
        write_all(w[k].cmd_fd, &stop, sizeof stop);
        close(w[k].cmd_fd);
        close(w[k].res_fd);
        waitpid(w[k].pid, NULL, 0);
    }
    sigaction(SIGPIPE, &old_sa, NULL);
    free(w);
    free(pf);
    return rc;
}

/* ---------------------------------------------------------------- outputs */
static bool run_ok(const tb_sweep_outcome *r)
{
    return r->status == 0 && r->arrived == r->n;
}

typedef struct method_summary {
    long runs, finished, failed, collided;
    long collisions;
    double atl_sum, mtl_sum, mk_sum;
    float atl_min, atl_max, mtl_min, mtl_max, mk_max;
    float clearance_min;
    long best, worst; /* result index */
} method_summary;

static void summarise(const tb_sweep_outcome *res, long n, tb_method m, method_summary *s)
{
    memset(s, 0, sizeof *s);
    s->atl_min = s->mtl_min = 1e30f;
    s->atl_max = s->mtl_max = s->mk_max = -1e30f;
    s->clearance_min = 1e30f;
    s->best = s->worst = -1;
    bool any_ok = false;
    for (long i = 0; i < n; i++)
        if (res[i].method == (int)m && run_ok(&res[i]))
            any_ok = true;
    for (long i = 0; i < n; i++) {
        const tb_sweep_outcome *r = &res[i];
        if (r->method != (int)m)
            continue;
        s->runs++;
        int col = r->robot_robot + r->robot_obstacle;
        s->collisions += col;
        if (col > 0)
            s->collided++;
        if (!run_ok(r)) {
            s->failed++;
        } else {
            s->finished++;
        }
        if (r->status != 0 || !isfinite(r->atl_px))
            continue;
        s->atl_sum += r->atl_px;
        s->mtl_sum += r->mtl_px;
        s->mk_sum += r->makespan_s;
        s->atl_min = fminf(s->atl_min, r->atl_px);
        s->atl_max = fmaxf(s->atl_max, r->atl_px);
        s->mtl_min = fminf(s->mtl_min, r->mtl_px);
        s->mtl_max = fmaxf(s->mtl_max, r->mtl_px);
        s->mk_max = fmaxf(s->mk_max, r->makespan_s);
        s->clearance_min = fminf(s->clearance_min, r->min_clearance_px);
        if (any_ok && !run_ok(r))
            continue; /* best and worst among the runs that finished */
        /* Ties within 0.01 px (float summation order) keep the lower rank. */
        if (s->best < 0 || r->atl_px < res[s->best].atl_px - 0.01f)
            s->best = i;
        if (s->worst < 0 || r->atl_px > res[s->worst].atl_px + 0.01f)
            s->worst = i;
    }
}

static void mkdir_p(const char *path)
{
    char buf[1024];
    snprintf(buf, sizeof buf, "%s", path);
    for (char *p = buf + 1; *p; p++)
        if (*p == '/') {
            *p = '\0';
            mkdir(buf, 0777);
            *p = '/';
        }
    mkdir(buf, 0777);
}

static void cfg_name_of(const engine *e, int64_t rank, char *name)
{
    int cfg[NSPP_MAX_ROBOTS];
    tb_sweep_config(e->sc->n_robots, e->o->samples, e->o->seed, rank, cfg);
    tb_sweep_config_name(e->sc->n_robots, cfg, name);
}

static void upper(char *dst, const char *src, size_t n)
{
    size_t i = 0;
    for (; src[i] && i + 1 < n; i++)
        dst[i] = (char)((src[i] >= 'a' && src[i] <= 'z') ? src[i] - 32 : src[i]);
    dst[i] = '\0';
}

static int write_runs(const engine *e, const char *dir, const tb_sweep_outcome *res, long n)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/runs.csv", dir);
    FILE *csv = fopen(path, "w");
    snprintf(path, sizeof path, "%s/runs.jsonl", dir);
    FILE *js = fopen(path, "w");
    if (!csv || !js) {
        if (csv)
            fclose(csv);
        if (js)
            fclose(js);
        return -1;
    }
    int nr = e->sc->n_robots;
    if (e->o->shard_index <= 1) {
        fprintf(csv, "method,config,rank,status,arrived,robots,atl_px,mtl_px,makespan_s,"
                     "robot_robot,robot_obstacle,min_clearance_px,steps");
        for (int i = 0; i < nr; i++)
            fprintf(csv, ",len_%d", i + 1);
        fprintf(csv, "\n");
    }
    for (long i = 0; i < n; i++) {
        const tb_sweep_outcome *r = &res[i];
        char name[TB_SWEEP_NAME_MAX];
        cfg_name_of(e, r->rank, name);
        const char *mn = tb_method_name((tb_method)r->method);
        fprintf(csv, "%s,%s,%lld,%d,%d,%d,%.2f,%.2f,%.3f,%d,%d,%.2f,%d", mn, name,
                (long long)r->rank, r->status, r->arrived, r->n, (double)r->atl_px,
                (double)r->mtl_px, (double)r->makespan_s, r->robot_robot, r->robot_obstacle,
                (double)r->min_clearance_px, r->steps);
        for (int k = 0; k < nr; k++)
            fprintf(csv, ",%.2f", (double)r->len_px[k]);
        fprintf(csv, "\n");
        fprintf(js,
                "{\"method\":\"%s\",\"config\":\"%s\",\"rank\":%lld,\"status\":%d,\"arrived\":%d,"
                "\"robots\":%d,\"atl_px\":%.2f,\"mtl_px\":%.2f,\"makespan_s\":%.3f,"
                "\"robot_robot\":%d,\"robot_obstacle\":%d,\"min_clearance_px\":%.2f,\"steps\":%d,"
                "\"len_px\":[",
                mn, name, (long long)r->rank, r->status, r->arrived, r->n,
                isfinite(r->atl_px) ? (double)r->atl_px : -1.0,
                isfinite(r->mtl_px) ? (double)r->mtl_px : -1.0, (double)r->makespan_s,
                r->robot_robot, r->robot_obstacle, (double)r->min_clearance_px, r->steps);
        for (int k = 0; k < nr; k++)
            fprintf(js, "%s%.2f", k ? "," : "", (double)r->len_px[k]);
        fprintf(js, "]}\n");
    }
    int bad = ferror(csv) || ferror(js);
    bad |= fclose(csv) != 0;
    bad |= fclose(js) != 0;
    return bad ? -1 : 0;
}

/* The summary table, to f (stdout and summary.txt). */
static void print_summary(const engine *e, FILE *f, const tb_sweep_outcome *res, long n,
                          const method_summary *sm, const tb_method *ms, int n_ms, int64_t count,
                          int64_t begin, int64_t end)
{
    fprintf(f, "sweep %s: %d robots, %lld configuration%s%s", e->sc->name, e->sc->n_robots,
            (long long)count, count == 1 ? "" : "s",
            e->o->samples > 0 ? " (seeded sample)" : " (robot 1 at P1)");
    if (e->o->shard_count > 1)
        fprintf(f, ", shard %d/%d = ranks %lld..%lld", e->o->shard_index, e->o->shard_count,
                (long long)begin, (long long)end - 1);
    fprintf(f, "\n");
    fprintf(f, "%-5s %5s %16s %16s %18s %11s %7s %8s  %-s\n", "", "runs",
            "ATL px min/mean", "MTL px min/mean", "ATL/MTL max px", "makespan s", "collide",
            "failed", "best / worst ATL");
    for (int k = 0; k < n_ms; k++) {
        const method_summary *s = &sm[k];
        char up[16], best[TB_SWEEP_NAME_MAX] = "-", worst[TB_SWEEP_NAME_MAX] = "-";
        upper(up, tb_method_name(ms[k]), sizeof up);
        if (s->best >= 0)
            cfg_name_of(e, res[s->best].rank, best);
        if (s->worst >= 0)
            cfg_name_of(e, res[s->worst].rank, worst);
        long ok = 0;
        for (long i = 0; i < n; i++)
            if (res[i].method == (int)ms[k] && res[i].status == 0 && isfinite(res[i].atl_px))
                ok++;
        double d = ok > 0 ? (double)ok : 1.0;
        char c1[40], c2[40], c3[40], c4[40];
        snprintf(c1, sizeof c1, "%.1f/%.1f", (double)s->atl_min, s->atl_sum / d);
        snprintf(c2, sizeof c2, "%.1f/%.1f", (double)s->mtl_min, s->mtl_sum / d);
        snprintf(c3, sizeof c3, "%.1f/%.1f", (double)s->atl_max, (double)s->mtl_max);
        snprintf(c4, sizeof c4, "%.1f/%.1f", s->mk_sum / d, (double)s->mk_max);
        if (ok == 0)
            snprintf(c1, sizeof c1, "-"), snprintf(c2, sizeof c2, "-"),
                snprintf(c3, sizeof c3, "-"), snprintf(c4, sizeof c4, "-");
        fprintf(f, "%-5s %5ld %16s %16s %18s %11s %7ld %8ld  %s(%s) / %s(%s)\n", up, s->runs, c1,
                c2, c3, c4, s->collided, s->failed, up, best, up, worst);
    }
    {
        int mi[TB_METHOD_COUNT];
        for (int k = 0; k < n_ms; k++)
            mi[k] = (int)ms[k];
        tb_tis_sweep_print(f, res, n, mi, n_ms);
    }
    fprintf(f, "collide = runs with a collision (begin-contact); failed = runs where a robot did"
               " not arrive or the run errored; makespan mean/max\n");
    for (int k = 0; k < n_ms; k++)
        fprintf(f, "  %s: %s\n", tb_method_name(ms[k]), tb_method_label(ms[k]));
}

/* s as the inside of a JSON string: '"' and '\\' escaped, control characters as \\u00XX
 * (a scenario's name may hold any of them). */
static void json_inner(FILE *f, const char *s)
{
    for (const unsigned char *u = (const unsigned char *)s; *u; u++) {
        if (*u == '"' || *u == '\\')
            fprintf(f, "\\%c", *u);
        else if (*u < 0x20 || *u == 0x7f)
            fprintf(f, "\\u%04x", *u);
        else
            fputc(*u, f);
    }
}

static void write_summary_json(const engine *e, const char *dir, const tb_sweep_outcome *res,
                               long n, const method_summary *sm, const tb_method *ms, int n_ms,
                               int64_t count)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    FILE *f = fopen(path, "w");
    if (!f)
        return;
    fputs("{\"scenario\":\"", f);
    json_inner(f, e->sc->name);
    fprintf(f, "\",\"robots\":%d,\"configurations\":%lld,\"samples\":%ld,"
               "\"seed\":%llu,\"shard\":\"%d/%d\",\"methods\":[",
            e->sc->n_robots, (long long)count, e->o->samples,
            (unsigned long long)e->o->seed, e->o->shard_index, e->o->shard_count);
    for (int k = 0; k < n_ms; k++) {
        const method_summary *s = &sm[k];
        long ok = 0;
        for (long i = 0; i < n; i++)
            if (res[i].method == (int)ms[k] && res[i].status == 0 && isfinite(res[i].atl_px))
                ok++;
        double d = ok > 0 ? (double)ok : 1.0;
        char best[TB_SWEEP_NAME_MAX] = "", worst[TB_SWEEP_NAME_MAX] = "";
        if (s->best >= 0)
            cfg_name_of(e, res[s->best].rank, best);
        if (s->worst >= 0)
            cfg_name_of(e, res[s->worst].rank, worst);
        fprintf(f,
                "%s{\"method\":\"%s\",\"label\":\"%s\",\"runs\":%ld,\"finished\":%ld,\"failed\":%ld,"
                "\"runs_with_collisions\":%ld,\"collisions\":%ld,"
                "\"atl_px\":{\"min\":%.2f,\"mean\":%.2f,\"max\":%.2f},"
                "\"mtl_px\":{\"min\":%.2f,\"mean\":%.2f,\"max\":%.2f},"
                "\"makespan_s\":{\"mean\":%.3f,\"max\":%.3f},\"min_clearance_px\":%.2f,"
                "\"best\":\"%s\",\"worst\":\"%s\"",
                k ? "," : "", tb_method_name(ms[k]), tb_method_label(ms[k]), s->runs, s->finished,
                s->failed, s->collided, s->collisions, ok ? (double)s->atl_min : -1.0,
                s->atl_sum / d, ok ? (double)s->atl_max : -1.0, ok ? (double)s->mtl_min : -1.0,
                s->mtl_sum / d, ok ? (double)s->mtl_max : -1.0, s->mk_sum / d,
                ok ? (double)s->mk_max : -1.0, ok ? (double)s->clearance_min : -1.0, best, worst);
        tb_tis_sweep_json(f, res, n, (int)ms[k]);
        fputc('}', f);
    }
    fprintf(f, "]}\n");
    fclose(f);
}

/* Fig. 16: at most 12 configurations (all when there are that few; otherwise the
 * first ones in order plus every method's best and worst). */
static void write_plots(const engine *e, const char *dir, const tb_sweep_outcome *res, long n,
                        const method_summary *sm, const tb_method *ms, int n_ms, int64_t begin,
                        int64_t end)
{
    enum { MAXG = 12 };
    int64_t ranks[MAXG];
    int ng = 0;
    for (int k = 0; k < n_ms && ng < MAXG; k++) {
        long idx[2] = {sm[k].best, sm[k].worst};
        for (int t = 0; t < 2; t++) {
            if (idx[t] < 0)
                continue;
            bool dup = false;
            for (int g = 0; g < ng; g++)
                dup |= ranks[g] == res[idx[t]].rank;
            if (!dup && ng < MAXG)
                ranks[ng++] = res[idx[t]].rank;
        }
    }
    for (int64_t r = begin; r < end && ng < MAXG; r++) {
        bool dup = false;
        for (int g = 0; g < ng; g++)
            dup |= ranks[g] == r;
        if (!dup)
            ranks[ng++] = r;
    }
    /* Sort by rank so the picture reads in configuration order. */
    for (int a = 1; a < ng; a++)
        for (int b = a; b > 0 && ranks[b - 1] > ranks[b]; b--) {
            int64_t t = ranks[b];
            ranks[b] = ranks[b - 1];
            ranks[b - 1] = t;
        }
    char names[MAXG][TB_SWEEP_NAME_MAX];
    const char *gnames[MAXG];
    const char *snames[TB_METHOD_COUNT];
    char sup[TB_METHOD_COUNT][16];
    float a[TB_METHOD_COUNT * MAXG], b[TB_METHOD_COUNT * MAXG];
    for (int g = 0; g < ng; g++) {
        cfg_name_of(e, ranks[g], names[g]);
        gnames[g] = names[g];
    }
    for (int s = 0; s < n_ms; s++) {
        upper(sup[s], tb_method_name(ms[s]), sizeof sup[s]);
        snames[s] = sup[s];
        for (int g = 0; g < ng; g++) {
            a[s * ng + g] = b[s * ng + g] = -1.0f;
            for (long i = 0; i < n; i++)
                if (res[i].method == (int)ms[s] && res[i].rank == ranks[g] && res[i].status == 0 &&
                    isfinite(res[i].atl_px)) {
                    a[s * ng + g] = res[i].atl_px;
                    b[s * ng + g] = res[i].mtl_px;
                }
        }
    }
    char path[1200], title[160];
    snprintf(path, sizeof path, "%s/fig16.png", dir);
    snprintf(title, sizeof title, "%s: ATL AND MTL PER CONFIGURATION (PX)", e->sc->name);
    if (tb_plot_bars(path, title, "ATL PX", "MTL PX", gnames, ng, snames, n_ms, a, b) != 0)
        fprintf(stderr, "sweep: cannot write %s\n", path);
    /* Histogram of ATL per method over every run. */
    float *vals[TB_METHOD_COUNT];
    int counts[TB_METHOD_COUNT];
    for (int s = 0; s < n_ms; s++) {
        vals[s] = malloc((size_t)(n > 0 ? n : 1) * sizeof(float));
        counts[s] = 0;
        if (!vals[s])
            continue;
        for (long i = 0; i < n; i++)
            if (res[i].method == (int)ms[s] && res[i].status == 0 && isfinite(res[i].atl_px))
                vals[s][counts[s]++] = res[i].atl_px;
    }
    snprintf(path, sizeof path, "%s/atl_hist.png", dir);
    snprintf(title, sizeof title, "%s: ATL DISTRIBUTION, %ld RUNS", e->sc->name, n);
    const float *cv[TB_METHOD_COUNT];
    for (int s = 0; s < n_ms; s++)
        cv[s] = vals[s];
    long per = n_ms > 0 ? n / n_ms : 0;
    int bins = per > 400 ? 60 : per > 50 ? 30 : 12;
    if (tb_plot_hist(path, title, "ATL PX", snames, n_ms, cv, counts, bins) != 0)
        fprintf(stderr, "sweep: cannot write %s\n", path);
    for (int s = 0; s < n_ms; s++)
        free(vals[s]);
}

static void rerun_with_frames(const engine *e, const char *dir, const tb_sweep_outcome *r,
                              const char *tag)
{
    char name[TB_SWEEP_NAME_MAX], frames[1400];
    cfg_name_of(e, r->rank, name);
    snprintf(frames, sizeof frames, "%s/%s_%s_%s", dir, tb_method_name((tb_method)r->method), tag,
             name);
    mkdir_p(frames);
    job j = {r->rank, (tb_method)r->method};
    tb_sweep_outcome out;
    /* In a child, so a crash or leak of the run loop cannot take the sweep with it. */
    fflush(stdout);
    pid_t pid = fork();
    if (pid == 0) {
        do_job(e, &j, frames, &out);
        _exit(out.status == 0 ? 0 : 1);
    }
    if (pid > 0)
        waitpid(pid, NULL, 0);
}

/* Everything after the runs: CSV/JSONL, summaries (file and stdout), plots, pictures.
 * workers <= 0: a merge (no timing line). Returns 0 or 3 (cannot write). */
static int finish(const engine *e, const char *dir, const tb_sweep_outcome *res, long n_jobs,
                  const tb_method *ms, int n_ms, int64_t count, int64_t begin, int64_t end,
                  double elapsed, int workers)
{
    const tb_sweep_opts *o = e->o;
    method_summary sm[TB_METHOD_COUNT];
    for (int k = 0; k < n_ms; k++)
        summarise(res, n_jobs, ms[k], &sm[k]);
    int out_rc = write_runs(e, dir, res, n_jobs);
    if (tb_tis_write_runs(dir, res, n_jobs, o->shard_index <= 1) != 0)
        out_rc = -1;
    write_summary_json(e, dir, res, n_jobs, sm, ms, n_ms, count);
    char path[1200];
    snprintf(path, sizeof path, "%s/summary.txt", dir);
    FILE *f = fopen(path, "w");
    if (f) {
        print_summary(e, f, res, n_jobs, sm, ms, n_ms, count, begin, end);
        if (workers > 0)
            fprintf(f, "%ld runs in %.1f s on %d workers (%.2f runs/s)\n", n_jobs, elapsed, workers,
                    elapsed > 0 ? (double)n_jobs / elapsed : 0.0);
        else
            fprintf(f, "%ld runs merged from %d shard directories\n", n_jobs, -workers);
        fclose(f);
    } else {
        out_rc = -1;
    }
    if (!o->quiet) {
        print_summary(e, stdout, res, n_jobs, sm, ms, n_ms, count, begin, end);
        if (workers > 0)
            printf("%ld runs in %.1f s on %d workers (%.2f runs/s); results in %s/\n", n_jobs,
                   elapsed, workers, elapsed > 0 ? (double)n_jobs / elapsed : 0.0, dir);
        else
            printf("%ld runs merged from %d shard directories; results in %s/\n", n_jobs, -workers,
                   dir);
        fflush(stdout);
    }
    write_plots(e, dir, res, n_jobs, sm, ms, n_ms, begin, end);
    if (o->pictures)
        for (int k = 0; k < n_ms; k++) {
            if (sm[k].best >= 0)
                rerun_with_frames(e, dir, &res[sm[k].best], "best");
            if (sm[k].worst >= 0 && sm[k].worst != sm[k].best)
                rerun_with_frames(e, dir, &res[sm[k].worst], "worst");
        }
    if (out_rc != 0) {
        fprintf(stderr, "sweep: cannot write the results in %s\n", dir);
        return 3;
    }
    return 0;
}

/* A value as runs.csv keeps it (printed with `decimals`, read back by the merge). */
static float csv_value(float v, int decimals)
{
    char buf[64];
    if (!isfinite(v))
        return v;
    snprintf(buf, sizeof buf, "%.*f", decimals, (double)v);
    return strtof(buf, NULL);
}

/* The summaries are computed from the per-run values as runs.csv has them, so a merge
 * of shards (which reads them back from runs.csv) gives the same summary byte for byte,
 * and a mean recomputed from runs.csv is the one printed. */
static void keep_csv_precision(tb_sweep_outcome *res, long n)
{
    for (long i = 0; i < n; i++) {
        tb_sweep_outcome *r = &res[i];
        r->atl_px = csv_value(r->atl_px, 2);
        r->mtl_px = csv_value(r->mtl_px, 2);
        r->makespan_s = csv_value(r->makespan_s, 3);
        r->min_clearance_px = csv_value(r->min_clearance_px, 2);
        for (int k = 0; k < r->n && k < NSPP_MAX_ROBOTS; k++)
            r->len_px[k] = csv_value(r->len_px[k], 2);
    }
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
static int plan_dir(const tb_scenario *sc, const char *out_dir, char *dir, size_t n, char *err,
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
    return plan_dir(sc, o->out_dir, p->dir, sizeof p->dir, err, err_len);
}

/* mkdir -p; then dir must be a directory. Returns 0, or 3 with one line on stderr. */
static int make_out_dir(const char *dir)
{
    mkdir_p(dir);
    struct stat stt;
    if (stat(dir, &stt) != 0) {
        fprintf(stderr, "sweep: cannot create %s: %s\n", dir, strerror(errno));
        return 3;
    }
    if (!S_ISDIR(stt.st_mode)) {
        fprintf(stderr, "sweep: cannot create %s: %s\n", dir, strerror(ENOTDIR));
        return 3;
    }
    return 0;
}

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

    job *jobs = calloc((size_t)(n_jobs > 0 ? n_jobs : 1), sizeof *jobs);
    tb_sweep_outcome *res = calloc((size_t)(n_jobs > 0 ? n_jobs : 1), sizeof *res);
    if (!jobs || !res) {
        fprintf(stderr, "sweep: out of memory for %ld runs\n", n_jobs);
        free(jobs);
        free(res);
        free(plan);
        return 3;
    }
    /* Only now, with every argument checked: the output directory. */
    if (make_out_dir(dir) != 0) {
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
    engine e = {sc, o, run, ctx, jobs, n_jobs};
    int workers = o->jobs > 0 ? o->jobs : (int)sysconf(_SC_NPROCESSORS_ONLN);
    double t0 = now_s();
    int rc = run_parallel(&e, workers, res);
    double elapsed = now_s() - t0;
    if (rc != 0) {
        fprintf(stderr, "sweep: cannot start worker processes: %s\n", strerror(errno));
        free(jobs);
        free(res);
        free(plan);
        return 3;
    }
    keep_csv_precision(res, n_jobs);
    tb_tis_keep_precision(res, n_jobs);
    int out_rc = finish(&e, dir, res, n_jobs, ms, n_ms, count, begin, end, elapsed, workers);
    free(jobs);
    free(res);
    free(plan);
    return out_rc;
}

/* ---------------------------------------------------------------- tb_run glue */
/* tb_run with frames off (or into frames_dir for the best/worst pictures). Runs that
 * ran but did not finish or collided (tb_run 1) are outcomes with status 0: the
 * arrivals and collisions say how they went. Rejected runs keep tb_run's status. */
static int run_with_tb_run(void *ctx, const tb_scenario *sc, tb_method m, const char *frames,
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
    return tb_sweep_run(sc, o, run_with_tb_run, NULL);
}

/* ---------------------------------------------------------------- merging shards */
static int cmp_outcome(const void *pa, const void *pb)
{
    const tb_sweep_outcome *a = pa, *b = pb;
    if (a->rank != b->rank)
        return a->rank < b->rank ? -1 : 1;
    return a->method - b->method;
}

/* ---- The merge's reader: every field of every row checked (see sweep.h). */

/* A field for a message: at most 40 bytes, anything but printable ASCII as '?'. */
static const char *shown(const char *f, char *buf, size_t n)
{
    size_t k = 0;
    for (; f[k] && k < 40 && k + 4 < n; k++)
        buf[k] = (f[k] >= 0x20 && f[k] < 0x7f) ? f[k] : '?';
    if (f[k] && k + 4 < n)
        buf[k++] = '.', buf[k++] = '.', buf[k++] = '.';
    buf[k] = '\0';
    return buf;
}

/* A decimal integer in [lo, hi]: an optional '-' and digits only, nothing else. */
static int field_int(const char *f, long long lo, long long hi, long long *out)
{
    const char *d = f + (*f == '-');
    if (*d < '0' || *d > '9')
        return -1;
    for (const char *q = d; *q; q++)
        if (*q < '0' || *q > '9')
            return -1;
    errno = 0;
    char *end;
    const long long v = strtoll(f, &end, 10);
    if (errno || *end || v < lo || v > hi)
        return -1;
    *out = v;
    return 0;
}

/* A finite float in [lo, hi] (as the sweep prints them: digits, '-', '.'); "nan" or
 * "-nan" when allow_nan (a run that did not run has no lengths). */
static int field_float(const char *f, double lo, double hi, bool allow_nan, float *out)
{
    if (allow_nan && (strcmp(f, "nan") == 0 || strcmp(f, "-nan") == 0)) {
        *out = NAN;
        return 0;
    }
    if (!*f)
        return -1;
    for (const char *q = f; *q; q++)
        if (!((*q >= '0' && *q <= '9') || *q == '-' || *q == '.'))
            return -1;
    errno = 0;
    char *end;
    const double v = strtod(f, &end);
    if (errno || *end || !isfinite(v) || !(v >= lo) || !(v <= hi))
        return -1;
    *out = (float)v;
    return 0;
}

static const char *const ROW_FIELDS[13] = {"method", "config", "rank", "status", "arrived", "robots", "atl_px",
                                           "mtl_px", "makespan_s", "robot_robot", "robot_obstacle",
                                           "min_clearance_px", "steps"};

/* The header line the sweep writes for n robots. */
static void row_header(int n, char *buf, size_t len)
{
    size_t at = 0;
    for (int k = 0; k < 13 + n && at < len; k++) {
        int w = k < 13 ? snprintf(buf + at, len - at, "%s%s", k ? "," : "", ROW_FIELDS[k])
                       : snprintf(buf + at, len - at, ",len_%d", k - 12);
        if (w < 0)
            break;
        at += (size_t)w;
    }
}

/* One runs.csv row back into an outcome. Returns 0, or -1 with what was expected in why. */
static int parse_row(const engine *e, char *line, tb_sweep_outcome *r, char *why, size_t why_len)
{
    char *f[16 + NSPP_MAX_ROBOTS], g[48];
    int nf = 0;
    for (char *p = line;;) {
        if (nf == 16 + NSPP_MAX_ROBOTS) {
            snprintf(why, why_len, "more than %d fields", 16 + NSPP_MAX_ROBOTS);
            return -1;
        }
        f[nf++] = p;
        p = strchr(p, ',');
        if (!p)
            break;
        *p++ = '\0';
    }
    const int nr = e->sc->n_robots;
    if (nf != 13 + nr) {
        snprintf(why, why_len, "expected %d fields (a runs.csv row of this %d-robot scenario), got %d", 13 + nr, nr,
                 nf);
        return -1;
    }
    tb_method m;
    if (tb_method_parse(f[0], &m)) {
        snprintf(why, why_len, "method: expected nspp, sda, roa or orca, got \"%s\"", shown(f[0], g, sizeof g));
        return -1;
    }
    memset(r, 0, sizeof *r);
    r->method = (int)m;
    const int64_t count = tb_sweep_count(nr, e->o->samples);
    long long v;
    if (field_int(f[2], 0, count - 1, &v)) {
        snprintf(why, why_len, "rank: expected an integer in 0 ... %lld, got \"%s\"", (long long)count - 1,
                 shown(f[2], g, sizeof g));
        return -1;
    }
    r->rank = v;
    char name[TB_SWEEP_NAME_MAX];
    cfg_name_of(e, r->rank, name);
    if (strcmp(name, f[1]) != 0) {
        snprintf(why, why_len, "configuration \"%s\" is not the one rank %lld gives (%s): merge with the "
                 "--samples/--seed (and map) the shards were run with", shown(f[1], g, sizeof g), v, name);
        return -1;
    }
    /* Integer fields: index, lower and upper bound. */
    static const struct { int k; long long lo; } ints[] = {{3, INT_MIN}, {4, 0}, {5, 0}, {9, 0}, {10, 0}, {12, 0}};
    long long iv[13] = {0};
    for (size_t t = 0; t < sizeof ints / sizeof ints[0]; t++) {
        const int k = ints[t].k;
        const long long hi = (k == 4 || k == 5) ? nr : INT_MAX;
        if (field_int(f[k], ints[t].lo, hi, &iv[k])) {
            snprintf(why, why_len, "%s: expected an integer in %lld ... %lld, got \"%s\"", ROW_FIELDS[k], ints[t].lo,
                     hi, shown(f[k], g, sizeof g));
            return -1;
        }
    }
    if (iv[5] != nr) {
        snprintf(why, why_len, "robots: expected %d (this scenario), got %lld", nr, iv[5]);
        return -1;
    }
    r->status = (int)iv[3];
    r->arrived = (int)iv[4];
    r->n = (int)iv[5];
    r->robot_robot = (int)iv[9];
    r->robot_obstacle = (int)iv[10];
    r->steps = (int)iv[12];
    /* Float fields: ATL and MTL may be NaN only for a run that did not run. */
    float *fl[4] = {&r->atl_px, &r->mtl_px, &r->makespan_s, &r->min_clearance_px};
    static const int fk[4] = {6, 7, 8, 11};
    for (int t = 0; t < 4; t++) {
        const bool nan_ok = t < 2 && r->status != 0;
        const double lo = t == 3 ? -FLT_MAX : 0.0, hi = t < 2 ? TB_SWEEP_LEN_MAX_PX : FLT_MAX;
        if (field_float(f[fk[t]], lo, hi, nan_ok, fl[t])) {
            if (t < 2)
                snprintf(why, why_len, "%s: expected a number in 0 ... %g%s, got \"%s\"", ROW_FIELDS[fk[t]],
                         TB_SWEEP_LEN_MAX_PX, nan_ok ? " or nan" : "", shown(f[fk[t]], g, sizeof g));
            else
                snprintf(why, why_len, "%s: expected a finite number%s, got \"%s\"", ROW_FIELDS[fk[t]],
                         t == 3 ? "" : " >= 0", shown(f[fk[t]], g, sizeof g));
            return -1;
        }
    }
    if (r->status != 0)
        r->atl_px = r->mtl_px = NAN;
    for (int k = 0; k < nr; k++)
        if (field_float(f[13 + k], 0.0, TB_SWEEP_LEN_MAX_PX, false, &r->len_px[k])) {
            snprintf(why, why_len, "len_%d: expected a number in 0 ... %g, got \"%s\"", k + 1, TB_SWEEP_LEN_MAX_PX,
                     shown(f[13 + k], g, sizeof g));
            return -1;
        }
    return 0;
}

int tb_sweep_read_runs(const tb_scenario *sc, const tb_sweep_opts *o, FILE *f, const char *path,
                       tb_sweep_outcome **rows, long *n_rows, long *cap, char *err, size_t err_len)
{
    tb_sweep_opts mo = *o;
    mo.shard_index = mo.shard_count = 1;
    engine e = {sc, &mo, NULL, NULL, NULL, 0};
    char header[64 + 8 * (13 + NSPP_MAX_ROBOTS)], why[512];
    row_header(sc->n_robots, header, sizeof header);
    char *line = NULL;
    size_t line_cap = 0;
    int rc = 0;
    long ln = 0;
    ssize_t got;
    errno = 0;
    while ((got = getline(&line, &line_cap, f)) >= 0) {
        ln++;
        size_t len = (size_t)got;
        if (len && line[len - 1] == '\n')
            line[--len] = '\0';
        if (len && line[len - 1] == '\r')
            line[--len] = '\0';
        if (memchr(line, '\0', len)) {
            snprintf(err, err_len, "sweep: %s:%ld: a NUL byte: not a runs.csv text", path, ln);
            rc = 2;
            break;
        }
        if (len > TB_SWEEP_LINE_MAX) {
            snprintf(err, err_len, "sweep: %s:%ld: line of %zu bytes, longer than TB_SWEEP_LINE_MAX (%d)", path, ln,
                     len, TB_SWEEP_LINE_MAX);
            rc = 2;
            break;
        }
        if (ln == 1 && strcmp(line, header) == 0)
            continue; /* the header (shard 1 only) */
        if (*n_rows >= TB_SWEEP_MAX_RUNS) {
            snprintf(err, err_len, "sweep: %s:%ld: more than TB_SWEEP_MAX_RUNS (%ld) rows in the merge", path, ln,
                     TB_SWEEP_MAX_RUNS);
            rc = 2;
            break;
        }
        if (*n_rows == *cap) {
            const long nc = *cap < 64 ? 64 : 2 * *cap;
            tb_sweep_outcome *nr = realloc(*rows, (size_t)nc * sizeof **rows);
            if (!nr) {
                snprintf(err, err_len, "sweep: %s:%ld: out of memory", path, ln);
                rc = 3;
                break;
            }
            *rows = nr;
            *cap = nc;
        }
        if (parse_row(&e, line, &(*rows)[*n_rows], why, sizeof why) != 0) {
            snprintf(err, err_len, "sweep: %s:%ld: %s", path, ln, why);
            rc = 2;
            break;
        }
        ++*n_rows;
    }
    if (rc == 0 && ferror(f)) {
        snprintf(err, err_len, "sweep: %s: cannot read: %s", path, strerror(errno ? errno : EIO));
        rc = 3;
    }
    free(line);
    return rc;
}

/* Read DIR/runs.csv of every shard directory into *rows. Returns 0, 2 or 3 (one line on
 * stderr). */
static int merge_read_dirs(const tb_scenario *sc, const tb_sweep_opts *o, const char *const *dirs, int n_dirs,
                           tb_sweep_outcome **rows, long *n_rows, long *cap)
{
    char err[TB_SWEEP_OUT_MAX + 512];
    for (int d = 0; d < n_dirs; d++) {
        char path[TB_SWEEP_OUT_MAX + 32];
        const size_t dl = strlen(dirs[d]);
        if (dl == 0 || dl > TB_SWEEP_OUT_MAX) {
            fprintf(stderr, "sweep: --merge: expected a directory of 1 ... %d characters, got %zu\n",
                    TB_SWEEP_OUT_MAX, dl);
            return 2;
        }
        snprintf(path, sizeof path, "%s/runs.csv", dirs[d]);
        FILE *f = fopen(path, "r");
        if (!f) {
            fprintf(stderr, "sweep: %s: cannot read: %s\n", path, strerror(errno));
            return 3;
        }
        struct stat st;
        if (fstat(fileno(f), &st) != 0 || !S_ISREG(st.st_mode)) {
            fprintf(stderr, "sweep: %s: not a regular file\n", path);
            fclose(f);
            return 2;
        }
        const int rc = tb_sweep_read_runs(sc, o, f, path, rows, n_rows, cap, err, sizeof err);
        fclose(f);
        if (rc != 0) {
            fprintf(stderr, "%s\n", err);
            return rc;
        }
    }
    if (*n_rows == 0) {
        fprintf(stderr, "sweep: --merge: no runs in the %d runs.csv file%s\n", n_dirs, n_dirs == 1 ? "" : "s");
        return 2;
    }
    return 0;
}

/* ---------------------------------------------------------------- merge completeness */
/* The directories that hold a runs.csv, in order, into kept; each one without is named
 * on stderr. Returns how many were kept. */
static int merge_present_dirs(const char *const *dirs, int n_dirs, const char **kept)
{
    int k = 0;
    for (int d = 0; d < n_dirs; d++) {
        char path[1200];
        snprintf(path, sizeof path, "%s/runs.csv", dirs[d]);
        if (access(path, R_OK) == 0)
            kept[k++] = dirs[d];
        else
            fprintf(stderr, "sweep: %s: %s (that shard failed or has not finished)\n", path,
                    strerror(errno));
    }
    return k;
}

/* N of the split the shard directories were run with, from the "shard":"I/N" of their
 * summary.json. 0 when no directory says, or they say different N. */
static int merge_shard_split(const char *const *dirs, int n_dirs)
{
    int shards = 0;
    for (int d = 0; d < n_dirs; d++) {
        char path[1200], buf[512];
        snprintf(path, sizeof path, "%s/summary.json", dirs[d]);
        FILE *f = fopen(path, "r");
        if (!f)
            continue;
        size_t len = fread(buf, 1, sizeof buf - 1, f);
        fclose(f);
        buf[len] = '\0';
        const char *t = strstr(buf, "\"shard\":\"");
        int i, n;
        if (!t || sscanf(t + 9, "%d/%d", &i, &n) != 2 || n < 1 || i < 1 || i > n)
            continue;
        if (shards != 0 && shards != n)
            return 0;
        shards = n;
    }
    return shards;
}

/* First index in res (sorted by rank) whose rank is >= rank. */
static long lower_rank(const tb_sweep_outcome *res, long n, int64_t rank)
{
    long lo = 0, hi = n;
    while (lo < hi) {
        long mid = lo + (hi - lo) / 2;
        if (res[mid].rank < rank)
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo;
}

/* Every rank 0..count-1 must have a run of each of the n_ms merged methods (res: sorted
 * by rank and method, no duplicates, only merged methods). Names each shard of the
 * split `shards` with missing runs, or (shards 0) the missing rank ranges. Returns the
 * number of missing runs. */
static int64_t merge_missing_runs(const tb_sweep_outcome *res, long n_res, int n_ms, int64_t count,
                                  int shards)
{
    int64_t missing = count * n_ms - (int64_t)n_res;
    if (missing <= 0)
        return 0;
    if (shards > 0) {
        for (int i = 1; i <= shards; i++) {
            int64_t b, e;
            tb_sweep_shard_range(count, i, shards, &b, &e);
            int64_t want = (e - b) * n_ms;
            int64_t got = lower_rank(res, n_res, e) - lower_rank(res, n_res, b);
            if (got < want)
                fprintf(stderr, "sweep: shard %d/%d (ranks %lld..%lld): %lld of %lld runs missing; "
                        "rerun it with --shard %d/%d into its directory and merge again\n",
                        i, shards, (long long)b, (long long)e - 1, (long long)(want - got),
                        (long long)want, i, shards);
        }
        return missing;
    }
    /* No split known: the ranges of ranks with runs missing. */
    int printed = 0, more = 0;
    int64_t next = 0, gap_lo = -1, gap_runs = 0;
    for (long i = 0; i <= n_res;) {
        int64_t r = count; /* the sentinel after the last row closes an open range */
        long j = i, have = n_ms;
        if (i < n_res) {
            r = res[i].rank;
            while (j < n_res && res[j].rank == r)
                j++;
            have = j - i;
        }
        if (r > next) { /* ranks next .. r-1 have no row at all */
            if (gap_lo < 0)
                gap_lo = next;
            gap_runs += (r - next) * n_ms;
        }
        if (have < n_ms) {
            if (gap_lo < 0)
                gap_lo = r;
            gap_runs += n_ms - have;
        } else if (gap_lo >= 0) {
            if (printed++ < 8)
                fprintf(stderr, "sweep: ranks %lld..%lld: %lld runs missing\n", (long long)gap_lo,
                        (long long)r - 1, (long long)gap_runs);
            else
                more++;
            gap_lo = -1;
            gap_runs = 0;
        }
        next = r + 1;
        i = i < n_res ? j : n_res + 1;
    }
    if (more > 0)
        fprintf(stderr, "sweep: ... and %d more ranges of missing ranks\n", more);
    return missing;
}

int tb_sweep_merge(const tb_scenario *sc, const tb_sweep_opts *o, const char *const *dirs,
                   int n_dirs)
{
    int n = sc->n_robots;
    if (n < 2 || n > NSPP_MAX_ROBOTS || n_dirs < 1) {
        fprintf(stderr, "sweep: merge needs a circle scenario and at least one directory\n");
        return 2;
    }
    if (n > TB_SWEEP_ENUM_MAX_ROBOTS && o->samples <= 0) {
        fprintf(stderr, "sweep: %s: %d robots were swept with --samples S; give the same\n",
                sc->file, n);
        return 2;
    }
    tb_sweep_opts mo = *o;
    mo.shard_index = mo.shard_count = 1;
    engine e = {sc, &mo, NULL, NULL, NULL, 0};
    char dir[TB_SWEEP_OUT_MAX + 32], err[TB_SWEEP_OUT_MAX + 256];
    if (plan_dir(sc, mo.out_dir, dir, sizeof dir, err, sizeof err) != 0) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    /* Shards without a runs.csv are named here and make the merge incomplete below. */
    const char **present = malloc((size_t)n_dirs * sizeof *present);
    if (!present)
        return 3;
    const int n_given = n_dirs;
    n_dirs = merge_present_dirs(dirs, n_dirs, present);
    dirs = present;
    long cap = 0, n_res = 0;
    tb_sweep_outcome *res = NULL;
    int rc = merge_read_dirs(sc, &mo, dirs, n_dirs, &res, &n_res, &cap);
    if (rc != 0) {
        free(res);
        free(present);
        return rc;
    }
    qsort(res, (size_t)n_res, sizeof *res, cmp_outcome);
    tb_tis_read_dirs(dirs, n_dirs, res, n_res);
    unsigned mask = 0;
    for (long i = 0; i < n_res; i++) {
        if (i > 0 && res[i].rank == res[i - 1].rank && res[i].method == res[i - 1].method) {
            fprintf(stderr, "sweep: rank %lld (%s) appears twice: overlapping shards\n",
                    (long long)res[i].rank, tb_method_name((tb_method)res[i].method));
            free(res);
            free(present);
            return 2;
        }
        mask |= 1u << res[i].method;
    }
    if (mo.methods)
        mask &= mo.methods;
    tb_method ms[TB_METHOD_COUNT];
    int n_ms = 0;
    for (int m = 0; m < TB_METHOD_COUNT; m++)
        if (mask & (1u << m))
            ms[n_ms++] = (tb_method)m;
    /* Keep only the selected methods. */
    long w = 0;
    for (long i = 0; i < n_res; i++)
        if (mask & (1u << res[i].method))
            res[w++] = res[i];
    n_res = w;
    if (n_res == 0 && n_dirs == n_given) {
        fprintf(stderr, "sweep: --merge: no runs of the --method selection in the runs.csv files\n");
        free(res);
        free(present);
        return 2;
    }
    int64_t count = tb_sweep_count(n, mo.samples);
    const int64_t missing = merge_missing_runs(res, n_res, n_ms > 0 ? n_ms : 1, count,
                                               merge_shard_split(dirs, n_dirs));
    free(present);
    if (missing > 0 || n_dirs < n_given) {
        fprintf(stderr, "sweep: merge incomplete: %lld of %lld runs missing%s; nothing written\n",
                (long long)missing, (long long)count * (n_ms > 0 ? n_ms : 1),
                n_dirs < n_given ? " (and shard directories without runs.csv)" : "");
        free(res);
        return 2;
    }
    if (make_out_dir(dir) != 0) {
        free(res);
        return 3;
    }
    int64_t begin = n_res ? res[0].rank : 0, end = n_res ? res[n_res - 1].rank + 1 : 0;
    e.run = run_with_tb_run;
    rc = finish(&e, dir, res, n_res, ms, n_ms, count, begin, end, 0.0, -n_dirs);
    free(res);
    return rc;
}
