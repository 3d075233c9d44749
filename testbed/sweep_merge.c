/* Merging shards: the runs.csv of every shard directory read back, checked complete
 * (missing shards named), and written out as one unsharded sweep (see sweep.h). */
#include "sweep_int.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "scenario.h"

static int cmp_outcome(const void *pa, const void *pb)
{
    const tb_sweep_outcome *a = pa, *b = pb;
    if (a->rank != b->rank)
        return a->rank < b->rank ? -1 : 1;
    return a->method - b->method;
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
    tb_sweep_engine e = {sc, &mo, NULL, NULL, NULL, 0};
    char dir[TB_SWEEP_OUT_MAX + 32], err[TB_SWEEP_OUT_MAX + 256];
    if (tb_sweep_plan_dir(sc, mo.out_dir, dir, sizeof dir, err, sizeof err) != 0) {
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
    if (tb_sweep_make_out_dir(dir) != 0) {
        free(res);
        return 3;
    }
    int64_t begin = n_res ? res[0].rank : 0, end = n_res ? res[n_res - 1].rank + 1 : 0;
    e.run = tb_sweep_run_with_tb_run;
    rc = tb_sweep_finish(&e, dir, res, n_res, ms, n_ms, count, begin, end, 0.0, -n_dirs);
    free(res);
    return rc;
}
