/* Fault injection: the spec and the sensor/actuator model (see faults.h, docs/faults.md). */
#include "faults.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

int tb_faults_none(const tb_faults *f)
{
    return f->pose_noise_px == 0.0f && f->heading_noise_rad == 0.0f && f->pose_latency_s == 0.0f &&
           f->latency_s == 0.0f && f->loss == 0.0f && f->wheel_gain == 0.0f && f->wheel_noise == 0.0f &&
           f->n_stalls == 0;
}

typedef struct key_range {
    const char *key;
    double hi;
    int open_hi; /* 1: hi itself is out */
} key_range;

static const key_range KEYS[] = {
    {"pose_noise_px", TB_FAULTS_MAX_NOISE_PX, 0}, {"heading_noise_rad", TB_FAULTS_MAX_HEADING_RAD, 0},
    {"pose_latency_s", TB_FAULTS_MAX_LATENCY_S, 0}, {"latency_s", TB_FAULTS_MAX_LATENCY_S, 0},
    {"loss", 1.0, 1}, {"wheel_gain", TB_FAULTS_MAX_GAIN, 0}, {"wheel_noise", TB_FAULTS_MAX_WHEEL_NOISE, 0},
};

static float *key_field(tb_faults *f, int k)
{
    float *fields[] = {&f->pose_noise_px, &f->heading_noise_rad, &f->pose_latency_s, &f->latency_s,
                       &f->loss, &f->wheel_gain, &f->wheel_noise};
    return fields[k];
}

int tb_faults_set(tb_faults *f, const char *key, double v, char *err, size_t err_len)
{
    if (!strcmp(key, "seed")) {
        if (!(v >= 0.0 && v <= 9007199254740992.0) || v != floor(v)) {
            snprintf(err, err_len, "expected a non-negative integer, got %.10g", v);
            return 2;
        }
        f->seed = (uint64_t)v;
        return 0;
    }
    for (int k = 0; k < (int)(sizeof KEYS / sizeof KEYS[0]); k++) {
        if (strcmp(key, KEYS[k].key))
            continue;
        if (!(v >= 0.0) || (KEYS[k].open_hi ? !(v < KEYS[k].hi) : !(v <= KEYS[k].hi))) {
            snprintf(err, err_len, "expected a number in [0, %g%s, got %.10g", KEYS[k].hi, KEYS[k].open_hi ? ")" : "]",
                     v);
            return 2;
        }
        *key_field(f, k) = (float)v;
        return 0;
    }
    snprintf(err, err_len,
             "unknown fault (faults: seed, pose_noise_px, heading_noise_rad, pose_latency_s, latency_s, loss, "
             "wheel_gain, wheel_noise, stall)");
    return 2;
}

int tb_faults_parse_kv(const char *arg, tb_faults *f, char *err, size_t err_len)
{
    char buf[1024];
    if (strlen(arg) >= sizeof buf || !*arg) {
        snprintf(err, err_len, "testbed: --faults: expected k=v,... of at most %zu characters", sizeof buf - 1);
        return 2;
    }
    memcpy(buf, arg, strlen(arg) + 1);
    int stalls_replaced = 0;
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        char *eq = strchr(tok, '=');
        if (!eq || eq == tok || !eq[1]) {
            snprintf(err, err_len, "testbed: --faults: expected key=value, got \"%.60s\"", tok);
            return 2;
        }
        *eq = '\0';
        const char *val = eq + 1;
        char *end;
        if (!strcmp(tok, "stall")) {
            errno = 0;
            const long robot = strtol(val, &end, 10);
            double at = -1.0;
            if (!errno && *end == '@' && robot >= 1 && robot <= 65535) {
                char *e2;
                at = strtod(end + 1, &e2);
                if (*e2 || e2 == end + 1 || !(at >= 0.0 && at < 1e6))
                    at = -1.0;
            }
            if (at < 0.0) {
                snprintf(err, err_len, "testbed: --faults: stall: expected ROBOT@AT_S (a priority, a time >= 0), got \"%.60s\"",
                         val);
                return 2;
            }
            if (!stalls_replaced) {
                f->n_stalls = 0;
                stalls_replaced = 1;
            }
            if (f->n_stalls == TB_FAULTS_MAX_STALLS) {
                snprintf(err, err_len, "testbed: --faults: stall: at most %d stalls", TB_FAULTS_MAX_STALLS);
                return 2;
            }
            f->stall[f->n_stalls].robot = (int)robot;
            f->stall[f->n_stalls].at_s = (float)at;
            f->n_stalls++;
            continue;
        }
        const double v = strtod(val, &end);
        if (*end || end == val || !isfinite(v)) {
            snprintf(err, err_len, "testbed: --faults: %s: expected a number, got \"%.60s\"", tok, val);
            return 2;
        }
        char why[256];
        if (tb_faults_set(f, tok, v, why, sizeof why)) {
            snprintf(err, err_len, "testbed: --faults: %s: %s", tok, why);
            return 2;
        }
    }
    return 0;
}

void tb_faults_describe(const tb_faults *f, char *buf, size_t n)
{
    if (tb_faults_none(f)) {
        snprintf(buf, n, "none");
        return;
    }
    size_t len = (size_t)snprintf(buf, n, "seed=%llu", (unsigned long long)f->seed);
    tb_faults c = *f;
    for (int k = 0; k < (int)(sizeof KEYS / sizeof KEYS[0]) && len < n; k++) {
        const float v = *key_field(&c, k);
        if (v != 0.0f)
            len += (size_t)snprintf(buf + len, n - len, " %s=%g", KEYS[k].key, (double)v);
    }
    for (int k = 0; k < f->n_stalls && len < n; k++)
        len += (size_t)snprintf(buf + len, n - len, " stall=%d@%g", f->stall[k].robot, (double)f->stall[k].at_s);
}

/* ---------------------------------------------------------------- random numbers */

uint64_t tb_fault_mix(uint64_t x)
{
    /* splitmix64's finaliser: a bijection that scatters every input bit. */
    x += 0x9E3779B97F4A7C15ull;
    x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
    x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
    return x ^ (x >> 31);
}

double tb_fault_uniform(uint64_t *state)
{
    *state += 0x9E3779B97F4A7C15ull;
    return (double)(tb_fault_mix(*state) >> 11) * (1.0 / 9007199254740992.0);
}

double tb_fault_gauss3(uint64_t *state)
{
    for (;;) {
        /* Box-Muller; resampled beyond 3 sigma (the truncation the bounds rely on). */
        const double u1 = tb_fault_uniform(state), u2 = tb_fault_uniform(state);
        if (u1 <= 0.0)
            continue;
        const double g = sqrt(-2.0 * log(u1)) * cos(6.283185307179586 * u2);
        if (fabs(g) <= 3.0)
            return g;
    }
}

/* ---------------------------------------------------------------- the model */

int tb_fault_sim_init(tb_fault_sim *s, const tb_faults *f, const int *prio, const nspp_vec *pos,
                      const float *heading, int n, float dt)
{
    memset(s, 0, sizeof *s);
    s->f = *f;
    s->n = n;
    s->delay_ticks = (int)lroundf(f->pose_latency_s / dt);
    for (int i = 0; i < n; i++) {
        tb_fault_robot *r = &s->r[i];
        r->rng = tb_fault_mix(f->seed * 0x100000001B3ull + (uint64_t)prio[i]);
        r->gain_l = (float)(1.0 + f->wheel_gain * (2.0 * tb_fault_uniform(&r->rng) - 1.0));
        r->gain_r = (float)(1.0 + f->wheel_gain * (2.0 * tb_fault_uniform(&r->rng) - 1.0));
        r->hist_n = s->delay_ticks + 1;
        r->hist_pos = malloc(sizeof(nspp_vec) * (size_t)r->hist_n);
        r->hist_heading = malloc(sizeof(float) * (size_t)r->hist_n);
        if (!r->hist_pos || !r->hist_heading) {
            tb_fault_sim_free(s);
            return -1;
        }
        for (int k = 0; k < r->hist_n; k++) {
            r->hist_pos[k] = pos[i];
            r->hist_heading[k] = heading[i];
        }
        r->stall_at_s = -1.0f;
        for (int k = 0; k < f->n_stalls; k++)
            if (f->stall[k].robot == prio[i] && (r->stall_at_s < 0.0f || f->stall[k].at_s < r->stall_at_s))
                r->stall_at_s = f->stall[k].at_s;
    }
    return 0;
}

void tb_fault_sim_free(tb_fault_sim *s)
{
    for (int i = 0; i < s->n; i++) {
        free(s->r[i].hist_pos);
        free(s->r[i].hist_heading);
        s->r[i].hist_pos = NULL;
        s->r[i].hist_heading = NULL;
    }
}

void tb_fault_sim_sense(tb_fault_sim *s, int i, nspp_vec true_pos, float true_heading, nspp_vec *est_pos,
                        float *est_heading)
{
    tb_fault_robot *r = &s->r[i];
    r->hist_pos[r->hist_head] = true_pos;
    r->hist_heading[r->hist_head] = true_heading;
    r->hist_head = (r->hist_head + 1) % r->hist_n;
    /* The oldest entry of a ring of delay + 1 poses is the pose delay ticks ago. */
    const int old = r->hist_head;
    nspp_vec p = r->hist_pos[old];
    float h = r->hist_heading[old];
    if (s->f.pose_noise_px > 0.0f) {
        p.x += (float)(s->f.pose_noise_px * tb_fault_gauss3(&r->rng));
        p.y += (float)(s->f.pose_noise_px * tb_fault_gauss3(&r->rng));
    }
    if (s->f.heading_noise_rad > 0.0f)
        h += (float)(s->f.heading_noise_rad * tb_fault_gauss3(&r->rng));
    *est_pos = p;
    *est_heading = nspp_control_wrap_angle(h);
}

int tb_fault_sim_stalled(const tb_fault_sim *s, int i, float time_s)
{
    return s->r[i].stall_at_s >= 0.0f && time_s >= s->r[i].stall_at_s;
}

nspp_wheels tb_fault_sim_wheels(tb_fault_sim *s, int i, nspp_wheels w, float time_s)
{
    tb_fault_robot *r = &s->r[i];
    if (tb_fault_sim_stalled(s, i, time_s)) {
        w.vl = w.vr = 0.0f;
        return w;
    }
    float nl = 1.0f, nr = 1.0f;
    if (s->f.wheel_noise > 0.0f) {
        nl = (float)(1.0 + s->f.wheel_noise * tb_fault_gauss3(&r->rng));
        nr = (float)(1.0 + s->f.wheel_noise * tb_fault_gauss3(&r->rng));
    }
    w.vl *= r->gain_l * nl;
    w.vr *= r->gain_r * nr;
    return w;
}
