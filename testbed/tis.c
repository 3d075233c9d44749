/* Time in state: the run and sweep summaries' breakdown (see tis.h). */
#include "tis.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "run.h"
#include "sweep.h"

/* Below this translation speed a baseline robot counts as not driving, px/s. */
#define TB_TIS_MOVING_PX_S 1.0f

static const char *const TIS_NAMES[TB_TIS_N] = {"driving", "rotating", "sector", "route", "yield", "give_way", "guard",
                                                        "aside", "stopped"};

const char *tb_tis_name(int k)
{
    return k >= 0 && k < TB_TIS_N ? TIS_NAMES[k] : "?";
}

void tb_tis_baseline_init(float *tis_s)
{
    for (int k = 0; k < TB_TIS_N; k++)
        tis_s[k] = (k == NSPP_TIS_DRIVING || k == NSPP_TIS_ROTATING || k == TB_TIS_STOPPED) ? 0.0f : NAN;
}

void tb_tis_baseline_tick(float *tis_s, float vl, float vr, float dt)
{
    const float v = 0.5f * (vl + vr), turn = 0.5f * (vr - vl);
    if (fabsf(v) > TB_TIS_MOVING_PX_S)
        tis_s[NSPP_TIS_DRIVING] += dt;
    else if (fabsf(turn) > TB_TIS_MOVING_PX_S)
        tis_s[NSPP_TIS_ROTATING] += dt;
    else
        tis_s[TB_TIS_STOPPED] += dt;
}

void tb_tis_from_agent(float *tis_s, const nspp_agent *a)
{
    for (int k = 0; k < NSPP_TIS_COUNT; k++)
        tis_s[k] = a->state_s[k];
    tis_s[TB_TIS_STOPPED] = a->state_s[NSPP_TIS_SECTOR] + a->state_s[NSPP_TIS_ROUTE] + a->state_s[NSPP_TIS_GUARD] +
                            a->state_s[NSPP_TIS_GIVE_WAY];
}

void tb_tis_run_mean(const tb_result *r, float *mean)
{
    for (int k = 0; k < TB_TIS_N; k++) {
        double acc = 0.0;
        for (int i = 0; i < r->n; i++)
            acc += r->robots[i].tis_s[k];
        mean[k] = r->n > 0 ? (float)(acc / r->n) : NAN;
    }
}

void tb_tis_print_run(FILE *f, const tb_result *r)
{
    float mean[TB_TIS_N];
    tb_tis_run_mean(r, mean);
    fprintf(f, "time in state (mean s per robot):");
    for (int k = 0; k < TB_TIS_N; k++) {
        if (isnan(mean[k]))
            fprintf(f, " %s -", TIS_NAMES[k]);
        else
            fprintf(f, " %s %.2f", TIS_NAMES[k], (double)mean[k]);
    }
    fputc('\n', f);
}

static void json_buckets(FILE *f, const float *v, int decimals)
{
    fputc('{', f);
    for (int k = 0; k < TB_TIS_N; k++) {
        fprintf(f, "%s\"%s\": ", k ? ", " : "", TIS_NAMES[k]);
        if (isnan(v[k]))
            fputs("null", f);
        else
            fprintf(f, "%.*f", decimals, (double)v[k]);
    }
    fputc('}', f);
}

void tb_tis_json_robot(FILE *f, const float *tis_s)
{
    fputs(", \"time_in_state_s\": ", f);
    json_buckets(f, tis_s, 3);
}

void tb_tis_json_run(FILE *f, const tb_result *r)
{
    float mean[TB_TIS_N];
    tb_tis_run_mean(r, mean);
    fputs("  \"time_in_state_s\": ", f);
    json_buckets(f, mean, 3);
    fputs(",\n", f);
}

void tb_tis_outcome(tb_sweep_outcome *out, const tb_result *r)
{
    tb_tis_run_mean(r, out->tis_s);
}

/* As tis.csv writes and reads it back ("%.3f"; NaN stays NaN). */
static float kept(float v)
{
    if (isnan(v))
        return v;
    char buf[48];
    snprintf(buf, sizeof buf, "%.3f", (double)v);
    return strtof(buf, NULL);
}

void tb_tis_keep_precision(tb_sweep_outcome *res, long n)
{
    for (long i = 0; i < n; i++)
        for (int k = 0; k < TB_TIS_N; k++)
            res[i].tis_s[k] = kept(res[i].tis_s[k]);
}

void tb_tis_sweep_mean(const tb_sweep_outcome *res, long n, int m, float *mean)
{
    for (int k = 0; k < TB_TIS_N; k++) {
        double acc = 0.0;
        long runs = 0, unknown = 0;
        for (long i = 0; i < n; i++) {
            if (res[i].method != m || res[i].status != 0)
                continue;
            if (isnan(res[i].tis_s[k]))
                unknown++;
            else
                acc += res[i].tis_s[k];
            runs++;
        }
        mean[k] = runs > 0 && unknown == 0 ? (float)(acc / runs) : NAN;
    }
}

void tb_tis_sweep_print(FILE *f, const tb_sweep_outcome *res, long n, const int *ms, int n_ms)
{
    fprintf(f, "time in state, mean s per robot and run:\n%-5s", "");
    for (int k = 0; k < TB_TIS_N; k++)
        fprintf(f, " %8s", TIS_NAMES[k]);
    fputc('\n', f);
    for (int j = 0; j < n_ms; j++) {
        float mean[TB_TIS_N];
        tb_tis_sweep_mean(res, n, ms[j], mean);
        char up[16];
        snprintf(up, sizeof up, "%s", tb_method_name((tb_method)ms[j]));
        for (char *c = up; *c; c++)
            if (*c >= 'a' && *c <= 'z')
                *c = (char)(*c - 'a' + 'A');
        fprintf(f, "%-5s", up);
        for (int k = 0; k < TB_TIS_N; k++) {
            if (isnan(mean[k]))
                fprintf(f, " %8s", "-");
            else
                fprintf(f, " %8.2f", (double)mean[k]);
        }
        fputc('\n', f);
    }
}

void tb_tis_sweep_json(FILE *f, const tb_sweep_outcome *res, long n, int m)
{
    float mean[TB_TIS_N];
    tb_tis_sweep_mean(res, n, m, mean);
    fputs(",\"time_in_state_s\":{", f);
    for (int k = 0; k < TB_TIS_N; k++) {
        fprintf(f, "%s\"%s\":", k ? "," : "", TIS_NAMES[k]);
        if (isnan(mean[k]))
            fputs("null", f);
        else
            fprintf(f, "%.3f", (double)mean[k]);
    }
    fputc('}', f);
}

int tb_tis_write_runs(const char *dir, const tb_sweep_outcome *res, long n, int header)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/tis.csv", dir);
    FILE *f = fopen(path, "w");
    if (!f)
        return -1;
    if (header) {
        fputs("method,rank", f);
        for (int k = 0; k < TB_TIS_N; k++)
            fprintf(f, ",%s_s", TIS_NAMES[k]);
        fputc('\n', f);
    }
    for (long i = 0; i < n; i++) {
        fprintf(f, "%s,%lld", tb_method_name((tb_method)res[i].method), (long long)res[i].rank);
        for (int k = 0; k < TB_TIS_N; k++)
            fprintf(f, isnan(res[i].tis_s[k]) ? ",nan" : ",%.3f", (double)res[i].tis_s[k]);
        fputc('\n', f);
    }
    const int bad = ferror(f);
    return (fclose(f) != 0 || bad) ? -1 : 0;
}

/* Rows are in (rank, method) order after the merge's sort: binary search. */
static tb_sweep_outcome *find_row(tb_sweep_outcome *res, long n, long long rank, int m)
{
    long lo = 0, hi = n;
    while (lo < hi) {
        const long mid = lo + (hi - lo) / 2;
        if (res[mid].rank < rank || (res[mid].rank == rank && res[mid].method < m))
            lo = mid + 1;
        else
            hi = mid;
    }
    return lo < n && res[lo].rank == rank && res[lo].method == m ? &res[lo] : NULL;
}

void tb_tis_read_dirs(const char *const *dirs, int n_dirs, tb_sweep_outcome *res, long n)
{
    for (long i = 0; i < n; i++)
        for (int k = 0; k < TB_TIS_N; k++)
            res[i].tis_s[k] = NAN;
    for (int d = 0; d < n_dirs; d++) {
        char path[1200], line[512];
        snprintf(path, sizeof path, "%s/tis.csv", dirs[d]);
        FILE *f = fopen(path, "r");
        if (!f)
            continue;
        while (fgets(line, sizeof line, f)) {
            char *save = NULL, *tok = strtok_r(line, ",\n", &save);
            tb_method m;
            if (!tok || tb_method_parse(tok, &m) != 0)
                continue;
            tok = strtok_r(NULL, ",\n", &save);
            char *end = NULL;
            const long long rank = tok ? strtoll(tok, &end, 10) : -1;
            if (!tok || *end != '\0')
                continue;
            float v[TB_TIS_N];
            int k = 0;
            for (; k < TB_TIS_N && (tok = strtok_r(NULL, ",\n", &save)) != NULL; k++) {
                v[k] = strtof(tok, &end);
                if (*end != '\0' || !(isnan(v[k]) || (v[k] >= 0.0f && v[k] < 1e9f)))
                    break;
            }
            tb_sweep_outcome *r = k == TB_TIS_N ? find_row(res, n, rank, (int)m) : NULL;
            if (r)
                memcpy(r->tis_s, v, sizeof v);
        }
        fclose(f);
    }
}
