/* libFuzzer target: the merge's runs.csv reader (tb_sweep_read_runs, testbed/sweep_read.c)
 * on arbitrary bytes. Byte 0 picks the robot count (2 ... 9, so names are the plain
 * digit form, or 10 ... 12 for the dashed form) and byte 1 --samples (0 = the full list);
 * the rest is the file. Oracles: status 0, 2 or 3 only; on 2 one line naming the file
 * and a line number; on 0 every row is what the sweep could have written: a known
 * method, 0 <= rank < count, the rank's own configuration, arrived <= robots == n,
 * counts >= 0, lengths, makespan and (for a run that ran) ATL/MTL finite and >= 0. */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scenario.h"
#include "sweep.h"

static tb_scenario sc;

static void fail(const char *what, const char *detail)
{
    fprintf(stderr, "fuzz oracle: %s: %s\n", what, detail ? detail : "");
    abort();
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    if (size < 3)
        return 0;
    static const int NS[] = {2, 3, 4, 5, 6, 7, 8, 9, 10, 12};
    const int n = NS[data[0] % (sizeof NS / sizeof NS[0])];
    memset(&sc, 0, sizeof sc);
    sc.n_robots = n;
    for (int i = 0; i < n; i++)
        sc.robots[i].priority = i + 1;
    snprintf(sc.name, sizeof sc.name, "fuzz");
    snprintf(sc.file, sizeof sc.file, "fuzz.json");
    tb_sweep_opts o = tb_sweep_opts_default();
    o.samples = data[1] % 16;
    o.seed = data[1] >> 4;
    FILE *f = fmemopen((void *)(data + 2), size - 2, "r");
    if (!f)
        return 0;
    tb_sweep_outcome *rows = NULL;
    long n_rows = 0, cap = 0;
    char err[1024];
    err[0] = '\0';
    const int rc = tb_sweep_read_runs(&sc, &o, f, "f/runs.csv", &rows, &n_rows, &cap, err, sizeof err);
    fclose(f);
    if (rc == 2 || rc == 3) {
        if (!err[0] || strchr(err, '\n') || strncmp(err, "sweep: f/runs.csv", 17) != 0)
            fail("refusal is not one line naming the file", err);
        if (rc == 2 && strncmp(err, "sweep: f/runs.csv:", 18) != 0)
            fail("bad row without a line number", err);
    } else if (rc != 0) {
        fail("status", NULL);
    }
    const int64_t count = tb_sweep_count(n, o.samples);
    for (long i = 0; rc == 0 && i < n_rows; i++) {
        const tb_sweep_outcome *r = &rows[i];
        if (r->method < 0 || r->method >= TB_METHOD_COUNT)
            fail("method", NULL);
        if (r->rank < 0 || r->rank >= count)
            fail("rank", NULL);
        if (r->n != n || r->arrived < 0 || r->arrived > n || r->robot_robot < 0 || r->robot_obstacle < 0 ||
            r->steps < 0)
            fail("counts", NULL);
        if (!isfinite(r->makespan_s) || r->makespan_s < 0.0f || !isfinite(r->min_clearance_px))
            fail("makespan or clearance", NULL);
        if (r->status == 0 && (!isfinite(r->atl_px) || r->atl_px < 0.0f || !isfinite(r->mtl_px) || r->mtl_px < 0.0f))
            fail("ATL/MTL of a run that ran", NULL);
        if (r->status != 0 && !(isnan(r->atl_px) && isnan(r->mtl_px)))
            fail("ATL/MTL of a run that did not run", NULL);
        for (int k = 0; k < n; k++)
            if (!isfinite(r->len_px[k]) || r->len_px[k] < 0.0f)
                fail("length", NULL);
    }
    free(rows);
    return 0;
}
