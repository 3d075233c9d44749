/* Fault injection (docs/faults.md): what the scenario's "faults" object and --faults ask
 * for, and the sensor and actuator model that applies it to each robot, deterministic
 * from the seed. The radio's share (latency, loss, silence of a stalled robot) lives in
 * bus.c; this file is the rest: noisy, delayed own poses, wheel gain and noise, stalls. */
#ifndef TB_FAULTS_H
#define TB_FAULTS_H

#include <stddef.h>
#include <stdint.h>
#include <nspp/control.h>
#include <nspp/types.h>

#define TB_FAULTS_MAX_STALLS 32
/* Bounds of each value (bad values are an exit 2). */
#define TB_FAULTS_MAX_NOISE_PX 50.0
#define TB_FAULTS_MAX_HEADING_RAD 0.5
#define TB_FAULTS_MAX_LATENCY_S 2.0
#define TB_FAULTS_MAX_GAIN 0.5
#define TB_FAULTS_MAX_WHEEL_NOISE 0.3 /* 3 sigma below 1: a wheel never turns backwards */

typedef struct tb_stall {
    int robot;  /* priority of the robot that stops */
    float at_s; /* from this simulated time on */
} tb_stall;

typedef struct tb_faults {
    uint64_t seed;
    float pose_noise_px;     /* sigma of each coordinate of the own pose, px (truncated at 3 sigma) */
    float heading_noise_rad; /* sigma of the own heading, rad (truncated at 3 sigma) */
    float pose_latency_s;    /* the own pose estimate is this old */
    float latency_s;         /* every peer message arrives this late */
    float loss;              /* each delivery is lost with this probability, [0, 1) */
    float wheel_gain;        /* per-wheel constant gain drawn in [1 - g, 1 + g] */
    float wheel_noise;       /* per-tick multiplicative wheel noise, sigma (truncated at 3 sigma) */
    int n_stalls;
    tb_stall stall[TB_FAULTS_MAX_STALLS];
} tb_faults;

/* No fault at all (the seed aside): the testbed then runs the ideal path unchanged. */
int tb_faults_none(const tb_faults *f);

/* Apply "k=v,k=v" (--faults) over f: the keys of the scenario's object, stall as
 * ROBOT@AT_S (the first stall= replaces the file's list, further ones add). Returns 0, or
 * 2 with one line (no newline) in err. */
int tb_faults_parse_kv(const char *arg, tb_faults *f, char *err, size_t err_len);

/* Check one numeric key against its range: 0, or 2 with the expected range in err
 * (the loader prefixes the JSON path). */
int tb_faults_set(tb_faults *f, const char *key, double v, char *err, size_t err_len);

/* "none" or "seed=1 pose_noise_px=3 ... stall=3@3" (the summary's faults line). */
void tb_faults_describe(const tb_faults *f, char *buf, size_t n);

/* The sensor and actuator model of one run. */
typedef struct tb_fault_robot {
    uint64_t rng;
    float gain_l, gain_r;   /* constant wheel gains */
    int hist_n;             /* poses in the history ring */
    nspp_vec *hist_pos;     /* true poses, newest at (hist_head - 1) */
    float *hist_heading;
    int hist_head;
    float stall_at_s;       /* < 0: never */
} tb_fault_robot;

typedef struct tb_fault_sim {
    tb_faults f;
    int n;
    int delay_ticks;        /* own-pose latency in ticks */
    tb_fault_robot r[NSPP_MAX_ROBOTS];
} tb_fault_sim;

/* Set up for n robots (priorities prio[i], true start poses) at tick dt. Returns 0, -1
 * out of memory. */
int tb_fault_sim_init(tb_fault_sim *s, const tb_faults *f, const int *prio, const nspp_vec *pos,
                      const float *heading, int n, float dt);
void tb_fault_sim_free(tb_fault_sim *s);

/* Record robot i's true pose of this tick and write its estimate (delayed, noisy). */
void tb_fault_sim_sense(tb_fault_sim *s, int i, nspp_vec true_pos, float true_heading, nspp_vec *est_pos,
                        float *est_heading);

/* The wheels that reach the ground: gains, noise, zero once stalled. */
nspp_wheels tb_fault_sim_wheels(tb_fault_sim *s, int i, nspp_wheels w, float time_s);

/* Robot i has stalled by time_s. */
int tb_fault_sim_stalled(const tb_fault_sim *s, int i, float time_s);

/* Deterministic helpers (also the bus's loss draw). */
uint64_t tb_fault_mix(uint64_t x);
double tb_fault_uniform(uint64_t *state);
/* Standard normal truncated at +-3. */
double tb_fault_gauss3(uint64_t *state);

#endif
