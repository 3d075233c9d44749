/* The merge's reader of one runs.csv: every field of every row checked (see sweep.h). */
#include "sweep_int.h"

#include <errno.h>
#include <float.h>
#include <limits.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "scenario.h"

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
static int parse_row(const tb_sweep_engine *e, char *line, tb_sweep_outcome *r, char *why, size_t why_len)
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
    tb_sweep_cfg_name_of(e, r->rank, name);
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
    tb_sweep_engine e = {sc, &mo, NULL, NULL, NULL, 0};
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
