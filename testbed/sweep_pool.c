/* The sweep's worker pool: forked processes that each run one job at a time, fed over a
 * pipe, results back over another; a worker that dies is recorded and replaced. */
#include "sweep_int.h"

#include <errno.h>
#include <math.h>
#include <poll.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "scenario.h"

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

/* Run one job in this process. */
void tb_sweep_do_job(const tb_sweep_engine *e, const tb_sweep_job *j, const char *frames, tb_sweep_outcome *out)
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

static void worker_loop(const tb_sweep_engine *e, int cmd_fd, int res_fd)
{
    long idx;
    while (read_all(cmd_fd, &idx, sizeof idx) == 0 && idx >= 0) {
        tb_sweep_outcome out;
        tb_sweep_do_job(e, &e->jobs[idx], NULL, &out);
        if (write_all(res_fd, &out, sizeof out) != 0)
            break;
    }
    _exit(0);
}

static int spawn(const tb_sweep_engine *e, worker *w, worker *all, int n_all)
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

double tb_sweep_now_s(void)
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
int tb_sweep_run_parallel(const tb_sweep_engine *e, int jobs, tb_sweep_outcome *results)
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
    double t0 = tb_sweep_now_s(), last = 0.0;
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
        double t = tb_sweep_now_s();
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
