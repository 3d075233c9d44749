/* The sweep's outputs: runs.csv and runs.jsonl, the summary (stdout, summary.txt,
 * summary.json), the two plots and the best/worst pictures (see sweep.h). */
#include "sweep_int.h"

#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "plot.h"
#include "scenario.h"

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

static void upper(char *dst, const char *src, size_t n)
{
    size_t i = 0;
    for (; src[i] && i + 1 < n; i++)
        dst[i] = (char)((src[i] >= 'a' && src[i] <= 'z') ? src[i] - 32 : src[i]);
    dst[i] = '\0';
}

static int write_runs(const tb_sweep_engine *e, const char *dir, const tb_sweep_outcome *res, long n)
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
        tb_sweep_cfg_name_of(e, r->rank, name);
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
static void print_summary(const tb_sweep_engine *e, FILE *f, const tb_sweep_outcome *res, long n,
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
            tb_sweep_cfg_name_of(e, res[s->best].rank, best);
        if (s->worst >= 0)
            tb_sweep_cfg_name_of(e, res[s->worst].rank, worst);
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

static void write_summary_json(const tb_sweep_engine *e, const char *dir, const tb_sweep_outcome *res,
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
            tb_sweep_cfg_name_of(e, res[s->best].rank, best);
        if (s->worst >= 0)
            tb_sweep_cfg_name_of(e, res[s->worst].rank, worst);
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
static void write_plots(const tb_sweep_engine *e, const char *dir, const tb_sweep_outcome *res, long n,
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
        tb_sweep_cfg_name_of(e, ranks[g], names[g]);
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

static void rerun_with_frames(const tb_sweep_engine *e, const char *dir, const tb_sweep_outcome *r,
                              const char *tag)
{
    char name[TB_SWEEP_NAME_MAX], frames[1400];
    tb_sweep_cfg_name_of(e, r->rank, name);
    snprintf(frames, sizeof frames, "%s/%s_%s_%s", dir, tb_method_name((tb_method)r->method), tag,
             name);
    mkdir_p(frames);
    tb_sweep_job j = {r->rank, (tb_method)r->method};
    tb_sweep_outcome out;
    /* In a child, so a crash or leak of the run loop cannot take the sweep with it. */
    fflush(stdout);
    pid_t pid = fork();
    if (pid == 0) {
        tb_sweep_do_job(e, &j, frames, &out);
        _exit(out.status == 0 ? 0 : 1);
    }
    if (pid > 0)
        waitpid(pid, NULL, 0);
}

/* Everything after the runs: CSV/JSONL, summaries (file and stdout), plots, pictures.
 * workers <= 0: a merge (no timing line). Returns 0 or 3 (cannot write). */
int tb_sweep_finish(const tb_sweep_engine *e, const char *dir, const tb_sweep_outcome *res, long n_jobs,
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
void tb_sweep_keep_csv_precision(tb_sweep_outcome *res, long n)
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

/* mkdir -p; then dir must be a directory. Returns 0, or 3 with one line on stderr. */
int tb_sweep_make_out_dir(const char *dir)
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
