/* Scenario loader: cJSON tree -> tb_scenario, with one clear line per error. */
#include "scenario.h"
#include "reach.h"

#include <cJSON.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <nspp/avoid.h>
#include <nspp/config.h>
#include <nspp/geom.h>
#include <nspp/grid.h>

#include "rosmap.h"
/* Largest scenario file, bytes (exactly this much is read; one byte more is an error). */
#define TB_SCENARIO_MAX_BYTES (64 << 20)
/* Longest move of a body in one tick, px: Box2D 2.4 moves a body at most
 * b2_maxTranslation = 2 m per step (TB_PX_PER_M = 100 px/m), so a faster robot or
 * moving obstacle would silently not get its speed. speed * tick above it is an error. */
#define TB_MAX_STEP_PX 200.0

typedef struct ctx {
    const char *file;
    char *err;
    size_t err_len;
    int failed;
} ctx;

/* Length of the well-formed UTF-8 sequence at s (1 ... 4), or 0 (RFC 3629: no overlong
 * form, no surrogate, nothing above U+10FFFF). *cp gets the code point. */
static int utf8_len(const unsigned char *s, size_t left, unsigned *cp)
{
    const unsigned c = s[0];
    int n;
    unsigned v, min;
    if (c < 0x80) {
        *cp = c;
        return 1;
    } else if ((c & 0xe0) == 0xc0) {
        n = 2, v = c & 0x1f, min = 0x80;
    } else if ((c & 0xf0) == 0xe0) {
        n = 3, v = c & 0x0f, min = 0x800;
    } else if ((c & 0xf8) == 0xf0) {
        n = 4, v = c & 0x07, min = 0x10000;
    } else {
        return 0;
    }
    if ((size_t)n > left)
        return 0;
    for (int k = 1; k < n; k++) {
        if ((s[k] & 0xc0) != 0x80)
            return 0;
        v = (v << 6) | (s[k] & 0x3f);
    }
    if (v < min || v > 0x10ffff || (v >= 0xd800 && v <= 0xdfff))
        return 0;
    *cp = v;
    return n;
}

/* Error messages are one line of text: what came from the input (a field name with a
 * newline, raw bytes near a syntax error, a string cut inside a UTF-8 sequence) is shown
 * with '?' for every control character (C0, DEL, C1) and every byte that is not
 * well-formed UTF-8, so nothing reaches the terminal as a control sequence. */
static void one_line(char *s)
{
    unsigned char *u = (unsigned char *)s;
    size_t left = strlen(s);
    while (*u) {
        unsigned cp;
        int n = utf8_len(u, left, &cp);
        if (n == 0 || cp < 0x20 || cp == 0x7f || (cp >= 0x80 && cp < 0xa0)) {
            const int k = n ? n : 1;
            memset(u, '?', (size_t)k);
            n = k;
        }
        u += n;
        left -= (size_t)n;
    }
}

static int fail(ctx *c, const char *path, const char *fmt, ...)
{
    if (c->failed)
        return -1;
    c->failed = 1;
    int k = snprintf(c->err, c->err_len, "%s: %s: ", c->file, path);
    if (k < 0 || (size_t)k >= c->err_len) {
        one_line(c->err);
        return -1;
    }
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(c->err + k, c->err_len - (size_t)k, fmt, ap);
    va_end(ap);
    one_line(c->err);
    return -1;
}

/* What a JSON value is, for "got ..." (strings quoted and cut at 40 characters). */
static const char *describe(const cJSON *v, char *buf, size_t n)
{
    if (cJSON_IsString(v)) {
        snprintf(buf, n, "\"%.40s%s\"", v->valuestring, strlen(v->valuestring) > 40 ? "..." : "");
    } else if (cJSON_IsNumber(v)) {
        if (!isfinite(v->valuedouble))
            snprintf(buf, n, "a number out of range (%s)", v->valuedouble > 0 ? "inf" : "-inf");
        else
            snprintf(buf, n, "%.10g", v->valuedouble);
    } else if (cJSON_IsBool(v)) {
        snprintf(buf, n, "%s", cJSON_IsTrue(v) ? "true" : "false");
    } else if (cJSON_IsNull(v)) {
        snprintf(buf, n, "null");
    } else if (cJSON_IsArray(v)) {
        snprintf(buf, n, "an array");
    } else if (cJSON_IsObject(v)) {
        snprintf(buf, n, "an object");
    } else {
        snprintf(buf, n, "an invalid value");
    }
    return buf;
}

static void join(char *out, size_t n, const char *base, const char *key)
{
    if (snprintf(out, n, "%s.%s", base, key) >= (int)n)
        out[n - 1] = '\0'; /* paths are short; a cut one still names the place */
}

static void join_idx(char *out, size_t n, const char *base, int i)
{
    if (snprintf(out, n, "%s[%d]", base, i) >= (int)n)
        out[n - 1] = '\0';
}

static int edit_distance(const char *a, const char *b)
{
    int prev[64], cur[64];
    const int la = (int)strlen(a), lb = (int)strlen(b);
    if (la >= 63 || lb >= 63)
        return 99;
    for (int j = 0; j <= lb; j++)
        prev[j] = j;
    for (int i = 1; i <= la; i++) {
        cur[0] = i;
        for (int j = 1; j <= lb; j++) {
            int d = prev[j - 1] + (a[i - 1] != b[j - 1]);
            if (prev[j] + 1 < d)
                d = prev[j] + 1;
            if (cur[j - 1] + 1 < d)
                d = cur[j - 1] + 1;
            cur[j] = d;
        }
        memcpy(prev, cur, sizeof(int) * (size_t)(lb + 1));
    }
    return prev[lb];
}

/* Reject unknown and duplicate fields: a typo must not be silently ignored. */
static int check_keys(ctx *c, const cJSON *obj, const char *path, const char *const *allowed)
{
    for (const cJSON *it = obj->child; it; it = it->next) {
        char p[256];
        join(p, sizeof p, path, it->string);
        for (const cJSON *jt = obj->child; jt != it; jt = jt->next)
            if (strcmp(jt->string, it->string) == 0)
                return fail(c, p, "duplicate field");
        int ok = 0, best = 99;
        const char *near = NULL;
        for (int k = 0; allowed[k]; k++) {
            if (strcmp(allowed[k], it->string) == 0)
                ok = 1;
            const int d = edit_distance(allowed[k], it->string);
            if (d < best) {
                best = d;
                near = allowed[k];
            }
        }
        if (ok)
            continue;
        char list[256] = "";
        for (int k = 0; allowed[k]; k++) {
            strncat(list, k ? ", " : "", sizeof list - strlen(list) - 1);
            strncat(list, allowed[k], sizeof list - strlen(list) - 1);
        }
        if (near && best <= 2)
            return fail(c, p, "unknown field (did you mean \"%s\"? fields here: %s)", near, list);
        return fail(c, p, "unknown field (fields here: %s)", list);
    }
    return 0;
}

static const cJSON *field(const cJSON *obj, const char *key)
{
    return cJSON_GetObjectItemCaseSensitive(obj, key);
}

static int missing(ctx *c, const char *path, const char *key)
{
    return fail(c, path, "missing field \"%s\"", key);
}

enum { ANY = 0, POSITIVE = 1, NONNEG = 2 };

/* A finite number; `req` 1 = required. Returns 0 and sets *out (default when absent). */
static int get_num(ctx *c, const cJSON *obj, const char *path, const char *key, int req,
                   int sign, double def, double *out, int *given)
{
    char p[256], g[96];
    join(p, sizeof p, path, key);
    const cJSON *v = field(obj, key);
    if (given)
        *given = v != NULL;
    if (!v) {
        if (req)
            return missing(c, path, key);
        *out = def;
        return 0;
    }
    const char *what = sign == POSITIVE ? "a positive number" : sign == NONNEG ? "a non-negative number" : "a number";
    if (!cJSON_IsNumber(v) || !isfinite(v->valuedouble))
        return fail(c, p, "expected %s, got %s", what, describe(v, g, sizeof g));
    const double x = v->valuedouble;
    if ((sign == POSITIVE && !(x > 0.0)) || (sign == NONNEG && x < 0.0))
        return fail(c, p, "expected %s, got %s", what, describe(v, g, sizeof g));
    *out = x;
    return 0;
}

static int get_int(ctx *c, const cJSON *obj, const char *path, const char *key, int req,
                   int lo, int hi, int def, int *out, int *given)
{
    char p[256], g[96];
    join(p, sizeof p, path, key);
    const cJSON *v = field(obj, key);
    if (given)
        *given = v != NULL;
    if (!v) {
        if (req)
            return missing(c, path, key);
        *out = def;
        return 0;
    }
    if (!cJSON_IsNumber(v) || !isfinite(v->valuedouble) || v->valuedouble != floor(v->valuedouble))
        return fail(c, p, "expected an integer, got %s", describe(v, g, sizeof g));
    if (v->valuedouble < lo || v->valuedouble > hi)
        return fail(c, p, "expected an integer in %d ... %d, got %s", lo, hi, describe(v, g, sizeof g));
    *out = (int)v->valuedouble;
    return 0;
}

/* [x, y]: two finite numbers (integers when `integer`). */
static int get_pair(ctx *c, const cJSON *v, const char *p, int integer, double xy[2])
{
    char g[96];
    if (!cJSON_IsArray(v) || cJSON_GetArraySize(v) != 2)
        return fail(c, p, "expected a point [x, y], got %s", describe(v, g, sizeof g));
    for (int k = 0; k < 2; k++) {
        const cJSON *e = cJSON_GetArrayItem(v, k);
        char pk[256];
        join_idx(pk, sizeof pk, p, k);
        if (!cJSON_IsNumber(e) || !isfinite(e->valuedouble))
            return fail(c, pk, "expected a number, got %s", describe(e, g, sizeof g));
        if (integer && e->valuedouble != floor(e->valuedouble))
            return fail(c, pk, "expected an integer (obstacle vertices are integer pixels), got %s",
                        describe(e, g, sizeof g));
        if (fabs(e->valuedouble) > TB_WORLD_MAX_PX)
            return fail(c, pk, "coordinate %s outside -%d ... %d", describe(e, g, sizeof g),
                        TB_WORLD_MAX_PX, TB_WORLD_MAX_PX);
        xy[k] = e->valuedouble;
    }
    return 0;
}

/* A container field: *out is the array or object, NULL when absent and optional. */
static int get_container(ctx *c, const cJSON *obj, const char *path, const char *key, int req,
                         const cJSON **out, int want_array)
{
    char p[256], g[96];
    join(p, sizeof p, path, key);
    const cJSON *v = field(obj, key);
    *out = NULL;
    if (!v)
        return req ? missing(c, path, key) : 0;
    if (want_array ? !cJSON_IsArray(v) : !cJSON_IsObject(v))
        return fail(c, p, "expected %s, got %s", want_array ? "an array" : "an object", describe(v, g, sizeof g));
    *out = v;
    return 0;
}

static int get_array(ctx *c, const cJSON *obj, const char *path, const char *key, int req,
                     const cJSON **out)
{
    return get_container(c, obj, path, key, req, out, 1);
}

static int get_object(ctx *c, const cJSON *obj, const char *path, const char *key, int req,
                      const cJSON **out)
{
    return get_container(c, obj, path, key, req, out, 0);
}

static int get_string(ctx *c, const cJSON *obj, const char *path, const char *key,
                      const char **out)
{
    char p[256], g[96];
    join(p, sizeof p, path, key);
    const cJSON *v = field(obj, key);
    *out = NULL;
    if (!v)
        return 0;
    if (!cJSON_IsString(v))
        return fail(c, p, "expected a string, got %s", describe(v, g, sizeof g));
    *out = v->valuestring;
    return 0;
}

static const char *const K_TOP[] = {"name", "world", "tick", "steps", "robots", "obstacles",
                                    "moving_obstacles", "nspp", "method", "faults", "$comment", NULL};
static const char *const K_WORLD[] = {"width", "height", "shape", NULL};
static const char *const K_ROBOT[] = {"priority", "radius", "start", "goal", "heading", "speed",
                                      "round_trips", NULL};
static const char *const K_OBST[] = {"polygon", NULL};
static const char *const K_MOVER[] = {"radius", "path", "speed", NULL};
static const char *const K_FAULTS[] = {"seed", "pose_noise_px", "heading_noise_rad", "pose_latency_s", "latency_s",
                                       "loss", "wheel_gain", "wheel_noise", "stall", NULL};
static const char *const K_STALL[] = {"robot", "at_s", NULL};
static const char *const K_NSPP[] = {"margin", "cell", "sector_h", "sector_deg", "paper_strict",
                                     "edge_spacing", "boundary_spacing", "window", "site_offset", "priority_mode", "steer_rad",
                                     "steer_gain", "narrow_gaps", "peer_lookahead", "follow", "park_aside", NULL};

static int parse_robot(ctx *c, const cJSON *r, const char *p, tb_robot_spec *rs, int *heading_given)
{
    char g[96], pk[256];
    if (!cJSON_IsObject(r))
        return fail(c, p, "expected an object, got %s", describe(r, g, sizeof g));
    if (check_keys(c, r, p, K_ROBOT))
        return -1;
    double x, xy[2];
    if (get_int(c, r, p, "priority", 1, 1, 1000000, 0, &rs->priority, NULL))
        return -1;
    if (get_num(c, r, p, "radius", 1, POSITIVE, 0, &x, NULL))
        return -1;
    rs->radius_px = (float)x;
    const cJSON *s = field(r, "start"), *t = field(r, "goal");
    if (!s)
        return missing(c, p, "start");
    join(pk, sizeof pk, p, "start");
    if (get_pair(c, s, pk, 0, xy))
        return -1;
    rs->start.x = (float)xy[0];
    rs->start.y = (float)xy[1];
    if (!t)
        return missing(c, p, "goal");
    join(pk, sizeof pk, p, "goal");
    if (get_pair(c, t, pk, 0, xy))
        return -1;
    rs->goal.x = (float)xy[0];
    rs->goal.y = (float)xy[1];
    if (get_num(c, r, p, "heading", 0, ANY, 0, &x, heading_given))
        return -1;
    /* One turn either way: 1e30 degrees would pass as a float and reach the sine as a
     * NaN (the library refuses -3e38 but not 1e30). */
    if (fabs(x) > 360.0) {
        join(pk, sizeof pk, p, "heading");
        return fail(c, pk, "expected degrees in -360 ... 360, got %.10g", x);
    }
    rs->heading_deg = (float)x;
    if (get_num(c, r, p, "speed", 0, POSITIVE, TB_DEFAULT_SPEED_PX_S, &x, NULL))
        return -1;
    rs->speed_px_s = (float)x;
    return get_int(c, r, p, "round_trips", 0, 0, 100000, 0, &rs->round_trips, NULL);
}

/* "faults": {"seed": 1, "pose_noise_px": 3, ..., "stall": [{"robot": 3, "at_s": 3.0}]} */
static int parse_faults(ctx *c, const cJSON *root, tb_faults *f)
{
    const cJSON *fo, *st;
    memset(f, 0, sizeof *f);
    if (get_object(c, root, "$", "faults", 0, &fo))
        return -1;
    if (!fo)
        return 0;
    if (check_keys(c, fo, "$.faults", K_FAULTS))
        return -1;
    for (int k = 0; K_FAULTS[k]; k++) {
        if (!strcmp(K_FAULTS[k], "stall"))
            continue;
        double x;
        int given;
        if (get_num(c, fo, "$.faults", K_FAULTS[k], 0, NONNEG, 0.0, &x, &given))
            return -1;
        char why[256], p[256];
        if (given && tb_faults_set(f, K_FAULTS[k], x, why, sizeof why)) {
            join(p, sizeof p, "$.faults", K_FAULTS[k]);
            return fail(c, p, "%s", why);
        }
    }
    if (get_array(c, fo, "$.faults", "stall", 0, &st))
        return -1;
    const int ns = st ? cJSON_GetArraySize(st) : 0;
    if (ns > TB_FAULTS_MAX_STALLS)
        return fail(c, "$.faults.stall", "%d stalls, at most %d", ns, TB_FAULTS_MAX_STALLS);
    for (int k = 0; k < ns; k++) {
        char p[256];
        join_idx(p, sizeof p, "$.faults.stall", k);
        const cJSON *e = cJSON_GetArrayItem(st, k);
        if (!cJSON_IsObject(e))
            return fail(c, p, "expected an object {\"robot\": PRIORITY, \"at_s\": TIME}");
        if (check_keys(c, e, p, K_STALL))
            return -1;
        double at;
        if (get_int(c, e, p, "robot", 1, 1, 65535, 0, &f->stall[k].robot, NULL) ||
            get_num(c, e, p, "at_s", 1, NONNEG, 0.0, &at, NULL))
            return -1;
        f->stall[k].at_s = (float)at;
    }
    f->n_stalls = ns;
    return 0;
}

static int parse_tree(ctx *c, const cJSON *root, tb_scenario *sc)
{
    char g[96], p[256], pk[256];
    double x;
    if (!cJSON_IsObject(root))
        return fail(c, "$", "expected an object, got %s", describe(root, g, sizeof g));
    if (check_keys(c, root, "$", K_TOP))
        return -1;

    const char *name, *comment;
    if (get_string(c, root, "$", "$comment", &comment) || get_string(c, root, "$", "name", &name))
        return -1;
    if (name) {
        const size_t len = strlen(name);
        if (len == 0 || len >= sizeof sc->name)
            return fail(c, "$.name", "expected a name of 1 ... %d bytes, got %zu", (int)sizeof sc->name - 1, len);
        for (size_t k = 0; k < len; k++)
            if ((unsigned char)name[k] < 0x20 || name[k] == 0x7f)
                return fail(c, "$.name", "expected a name without control characters (byte %zu is 0x%02x)", k,
                            (unsigned)(unsigned char)name[k]);
        memcpy(sc->name, name, len + 1);
    } else {
        /* Default: the file name without its extension. */
        const char *b = strrchr(c->file, '/');
        b = b ? b + 1 : c->file;
        const char *dot = strrchr(b, '.');
        const size_t len = dot && dot > b ? (size_t)(dot - b) : strlen(b);
        if (len == 0 || len >= sizeof sc->name)
            return fail(c, "$", "the file name gives no name of 1 ... %d bytes (it has %zu): add \"name\"",
                        (int)sizeof sc->name - 1, len);
        memcpy(sc->name, b, len);
        sc->name[len] = '\0';
    }

    const cJSON *w;
    if (get_object(c, root, "$", "world", 1, &w) || check_keys(c, w, "$.world", K_WORLD))
        return -1;
    if (get_int(c, w, "$.world", "width", 1, 1, TB_WORLD_MAX_PX, 0, &sc->width_px, NULL) ||
        get_int(c, w, "$.world", "height", 1, 1, TB_WORLD_MAX_PX, 0, &sc->height_px, NULL))
        return -1;
    const char *shape;
    if (get_string(c, w, "$.world", "shape", &shape))
        return -1;
    sc->circle = 0;
    if (shape && strcmp(shape, "circle") == 0)
        sc->circle = 1;
    else if (shape && strcmp(shape, "rect") != 0)
        return fail(c, "$.world.shape", "expected \"rect\" or \"circle\", got \"%.40s\"", shape);

    if (get_num(c, root, "$", "tick", 0, POSITIVE, TB_DEFAULT_TICK_S, &x, NULL))
        return -1;
    sc->tick_s = (float)x;
    if (get_int(c, root, "$", "steps", 0, 1, 100000000, TB_DEFAULT_STEPS, &sc->steps, NULL))
        return -1;

    const cJSON *robots;
    if (get_array(c, root, "$", "robots", 1, &robots))
        return -1;
    const int nr = cJSON_GetArraySize(robots);
    if (nr < 1)
        return fail(c, "$.robots", "expected at least one robot, got an empty array");
    if (nr > NSPP_MAX_ROBOTS)
        return fail(c, "$.robots", "%d robots, more than NSPP_MAX_ROBOTS (%d)", nr, NSPP_MAX_ROBOTS);
    sc->n_robots = nr;
    for (int i = 0; i < nr; i++) {
        join_idx(p, sizeof p, "$.robots", i);
        int hg = 0;
        tb_robot_spec *rs = &sc->robots[i];
        if (parse_robot(c, cJSON_GetArrayItem(robots, i), p, rs, &hg))
            return -1;
        if (!hg) /* default: face the goal */
            rs->heading_deg = (float)(atan2(rs->goal.y - rs->start.y, rs->goal.x - rs->start.x) * 180.0 / 3.14159265358979323846);
    }

    const cJSON *obs;
    if (get_array(c, root, "$", "obstacles", 0, &obs))
        return -1;
    sc->n_obstacles = obs ? cJSON_GetArraySize(obs) : 0;
    if (sc->n_obstacles > NSPP_MAX_OBSTACLES)
        return fail(c, "$.obstacles", "%d obstacles, more than NSPP_MAX_OBSTACLES (%d)", sc->n_obstacles,
                    NSPP_MAX_OBSTACLES);
    for (int i = 0; i < sc->n_obstacles; i++) {
        const cJSON *o = cJSON_GetArrayItem(obs, i), *poly;
        join_idx(p, sizeof p, "$.obstacles", i);
        if (!cJSON_IsObject(o))
            return fail(c, p, "expected an object {\"polygon\": [[x, y], ...]}, got %s", describe(o, g, sizeof g));
        if (check_keys(c, o, p, K_OBST) || get_array(c, o, p, "polygon", 1, &poly))
            return -1;
        join(pk, sizeof pk, p, "polygon");
        const int n = cJSON_GetArraySize(poly);
        if (n > NSPP_MAX_POLY_VERTICES)
            return fail(c, pk, "%d vertices, more than NSPP_MAX_POLY_VERTICES (%d)", n, NSPP_MAX_POLY_VERTICES);
        sc->obstacles[i].n = n;
        for (int k = 0; k < n; k++) {
            char pv[256];
            double xy[2];
            join_idx(pv, sizeof pv, pk, k);
            if (get_pair(c, cJSON_GetArrayItem(poly, k), pv, 1, xy))
                return -1;
            sc->obstacles[i].v[k].x = (int32_t)xy[0];
            sc->obstacles[i].v[k].y = (int32_t)xy[1];
        }
    }

    const cJSON *mov;
    if (get_array(c, root, "$", "moving_obstacles", 0, &mov))
        return -1;
    sc->n_movers = mov ? cJSON_GetArraySize(mov) : 0;
    if (sc->n_movers > NSPP_MAX_MOVERS)
        return fail(c, "$.moving_obstacles", "%d moving obstacles, more than NSPP_MAX_MOVERS (%d)", sc->n_movers,
                    NSPP_MAX_MOVERS);
    for (int i = 0; i < sc->n_movers; i++) {
        const cJSON *m = cJSON_GetArrayItem(mov, i), *path;
        tb_mover_spec *ms = &sc->movers[i];
        join_idx(p, sizeof p, "$.moving_obstacles", i);
        if (!cJSON_IsObject(m))
            return fail(c, p, "expected an object, got %s", describe(m, g, sizeof g));
        if (check_keys(c, m, p, K_MOVER) || get_num(c, m, p, "radius", 1, POSITIVE, 0, &x, NULL))
            return -1;
        ms->radius_px = (float)x;
        if (get_num(c, m, p, "speed", 1, NONNEG, 0, &x, NULL))
            return -1;
        ms->speed_px_s = (float)x;
        if (get_array(c, m, p, "path", 1, &path))
            return -1;
        join(pk, sizeof pk, p, "path");
        const int n = cJSON_GetArraySize(path);
        if (n < 1)
            return fail(c, pk, "expected at least one point, got an empty array");
        if (n > NSPP_MAX_MOVER_POINTS)
            return fail(c, pk, "%d points, more than NSPP_MAX_MOVER_POINTS (%d)", n, NSPP_MAX_MOVER_POINTS);
        ms->n = n;
        for (int k = 0; k < n; k++) {
            char pv[256];
            double xy[2];
            join_idx(pv, sizeof pv, pk, k);
            if (get_pair(c, cJSON_GetArrayItem(path, k), pv, 1, xy))
                return -1;
            ms->path[k].x = (int32_t)xy[0];
            ms->path[k].y = (int32_t)xy[1];
        }
    }

    const cJSON *ns;
    tb_nspp_spec *np = &sc->nspp;
    memset(np, 0, sizeof *np);
    if (get_object(c, root, "$", "nspp", 0, &ns))
        return -1;
    np->margin_px = TB_DEFAULT_MARGIN_PX;
    np->cell_px = NSPP_GRID_DEFAULT_CELL_PX;
    np->sector_h = TB_DEFAULT_SECTOR_H;
    np->sector_deg = TB_DEFAULT_SECTOR_DEG;
    if (ns) {
        if (check_keys(c, ns, "$.nspp", K_NSPP))
            return -1;
        if (get_num(c, ns, "$.nspp", "margin", 0, NONNEG, TB_DEFAULT_MARGIN_PX, &x, &np->set.margin))
            return -1;
        np->margin_px = (float)x;
        if (get_int(c, ns, "$.nspp", "cell", 0, 1, 1000, NSPP_GRID_DEFAULT_CELL_PX, &np->cell_px, &np->set.cell))
            return -1;
        if (get_num(c, ns, "$.nspp", "sector_h", 0, POSITIVE, TB_DEFAULT_SECTOR_H, &x, &np->set.sector_h))
            return -1;
        if (x < 4.0)
            return fail(c, "$.nspp.sector_h", "expected h >= 4 (paper §3.4: R_j = h * L_j, 4 <= h), got %.10g", x);
        np->sector_h = (float)x;
        if (get_num(c, ns, "$.nspp", "sector_deg", 0, POSITIVE, TB_DEFAULT_SECTOR_DEG, &x, &np->set.sector_deg))
            return -1;
        if (x < 30.0 || x > 180.0)
            return fail(c, "$.nspp.sector_deg",
                        "expected a half-angle in [30, 180] degrees (paper §3.4: Theta_j > 30), got %.10g", x);
        np->sector_deg = (float)x;
        if (get_num(c, ns, "$.nspp", "edge_spacing", 0, POSITIVE, 0, &x, &np->set.edge_spacing))
            return -1;
        np->edge_spacing_px = (float)x;
        if (get_num(c, ns, "$.nspp", "boundary_spacing", 0, POSITIVE, 0, &x, &np->set.boundary_spacing))
            return -1;
        np->boundary_spacing_px = (float)x;
        const cJSON *ps = field(ns, "paper_strict");
        if (ps) {
            if (!cJSON_IsBool(ps))
                return fail(c, "$.nspp.paper_strict", "expected true or false, got %s", describe(ps, g, sizeof g));
            np->paper_strict = cJSON_IsTrue(ps);
            np->set.paper_strict = 1;
        }
        if (get_num(c, ns, "$.nspp", "window", 0, NONNEG, 0.0, &x, &np->set.window))
            return -1;
        if (x != 0.0 && x < 1.0)
            return fail(c, "$.nspp.window", "expected 0 (the full diagram) or a window of at least 1 px, got %.10g", x);
        np->window_px = (float)x;
        if (get_num(c, ns, "$.nspp", "site_offset", 0, NONNEG, 0.0, &x, &np->set.site_offset))
            return -1;
        np->site_offset_px = (float)x;
        const cJSON *pm = field(ns, "priority_mode");
        if (pm) {
            if (cJSON_IsString(pm) && strcmp(pm->valuestring, "path") == 0)
                np->priority_mode = NSPP_PRIORITY_PATH;
            else if (cJSON_IsString(pm) && strcmp(pm->valuestring, "moving") == 0)
                np->priority_mode = NSPP_PRIORITY_MOVING;
            else
                return fail(c, "$.nspp.priority_mode", "expected \"path\" or \"moving\", got %s",
                            describe(pm, g, sizeof g));
            np->set.priority_mode = 1;
        }
        if (get_num(c, ns, "$.nspp", "steer_rad", 0, NONNEG, 0.0, &x, &np->set.steer))
            return -1;
        if (x >= 1.5707963)
            return fail(c, "$.nspp.steer_rad", "expected 0 (the paper's law) or a heading error below pi/2 rad, got %.10g", x);
        np->steer_rad = (float)x;
        if (get_num(c, ns, "$.nspp", "steer_gain", 0, POSITIVE, 1.0, &x, &np->set.steer_gain))
            return -1;
        if (x > 1.0)
            return fail(c, "$.nspp.steer_gain", "expected a gain in (0, 1], got %.10g", x);
        np->steer_gain = (float)x;
        const cJSON *pa = field(ns, "park_aside");
        if (pa) {
            if (!cJSON_IsBool(pa))
                return fail(c, "$.nspp.park_aside", "expected true or false, got %s", describe(pa, g, sizeof g));
            np->park_aside = cJSON_IsTrue(pa);
            np->set.park_aside = 1;
        }
        const cJSON *ng = field(ns, "narrow_gaps");
        if (ng) {
            if (!cJSON_IsBool(ng))
                return fail(c, "$.nspp.narrow_gaps", "expected true or false, got %s", describe(ng, g, sizeof g));
            np->narrow_gaps = cJSON_IsTrue(ng);
            np->set.narrow_gaps = 1;
        }
        if (get_num(c, ns, "$.nspp", "peer_lookahead", 0, NONNEG, 0.0, &x, &np->set.peer_lookahead))
            return -1;
        if (x > 2.0)
            return fail(c, "$.nspp.peer_lookahead", "expected a horizon in [0, 2] s, got %.10g", x);
        np->peer_lookahead_s = (float)x;
        if (get_num(c, ns, "$.nspp", "follow", 0, NONNEG, 0.0, &x, &np->set.follow))
            return -1;
        if (x > 90.0)
            return fail(c, "$.nspp.follow", "expected an angle in [0, 90] degrees, got %.10g", x);
        np->follow_deg = (float)x;
    }

    if (parse_faults(c, root, &sc->faults))
        return -1;

    const char *method;
    if (get_string(c, root, "$", "method", &method))
        return -1;
    sc->method = TB_METHOD_NSPP;
    if (method && tb_method_parse(method, &sc->method) != 0)
        return fail(c, "$.method", "expected \"nspp\", \"sda\", \"roa\", \"orca\" or \"whca\", got \"%.40s\"", method);
    return 0;
}

/* ------------------------------------------------------------------ semantic checks */

static double dist_to_boundary(const tb_scenario *sc, nspp_vec q)
{
    if (sc->circle) {
        const double cx = sc->width_px * 0.5, cy = sc->height_px * 0.5;
        const double r = (sc->width_px < sc->height_px ? sc->width_px : sc->height_px) * 0.5;
        return r - hypot(q.x - cx, q.y - cy);
    }
    double d = q.x;
    if (q.y < d)
        d = q.y;
    if (sc->width_px - q.x < d)
        d = sc->width_px - q.x;
    if (sc->height_px - q.y < d)
        d = sc->height_px - q.y;
    return d;
}

static int check_point(ctx *c, const tb_scenario *sc, int i, const char *which, nspp_vec q)
{
    char p[256];
    snprintf(p, sizeof p, "$.robots[%d].%s", i, which);
    const tb_robot_spec *r = &sc->robots[i];
    const double clear = r->radius_px + sc->nspp.margin_px;
    const double db = dist_to_boundary(sc, q);
    if (db < 0.0)
        return fail(c, p, "[%g, %g] is outside the world", q.x, q.y);
    if (db < clear)
        return fail(c, p, "[%g, %g] is %.1f px from the world boundary, closer than radius + margin (%g px)", q.x,
                    q.y, db, clear);
    for (int k = 0; k < sc->n_obstacles; k++) {
        const float d = nspp_geom_dist_point_polygon(q, sc->obstacles[k].v, sc->obstacles[k].n);
        if (d < clear) {
            if (d <= 0.0f)
                return fail(c, p, "[%g, %g] is inside obstacle $.obstacles[%d]", q.x, q.y, k);
            return fail(c, p, "[%g, %g] is %.1f px from obstacle $.obstacles[%d], closer than radius + margin (%g px)",
                        q.x, q.y, d, k, clear);
        }
    }
    return 0;
}

static int check_semantics(ctx *c, tb_scenario *sc)
{
    char p[256];
    if (!(sc->tick_s > 0.0f) || !isfinite(sc->tick_s))
        return fail(c, "$.tick", "expected a positive number, got %g", sc->tick_s);
    if (sc->steps < 1)
        return fail(c, "$.steps", "expected a positive integer, got %d", sc->steps);
    if (sc->width_px < 4 * sc->nspp.cell_px || sc->height_px < 4 * sc->nspp.cell_px)
        return fail(c, "$.world", "%d x %d px is too small for %d px cells", sc->width_px, sc->height_px,
                    sc->nspp.cell_px);
    const long cw = (sc->width_px + sc->nspp.cell_px - 1) / sc->nspp.cell_px;
    const long ch = (sc->height_px + sc->nspp.cell_px - 1) / sc->nspp.cell_px;
    if (cw * ch > NSPP_GRID_MAX_CELLS)
        return fail(c, "$.world", "%d x %d px at %d px cells needs %ld grid cells, more than NSPP_GRID_MAX_CELLS (%d); "
                    "use a larger nspp.cell", sc->width_px, sc->height_px, sc->nspp.cell_px, cw * ch,
                    NSPP_GRID_MAX_CELLS);
    if (sc->n_robots < 1 || sc->n_robots > NSPP_MAX_ROBOTS)
        return fail(c, "$.robots", "%d robots, expected 1 ... NSPP_MAX_ROBOTS (%d)", sc->n_robots, NSPP_MAX_ROBOTS);
    if (sc->n_obstacles > NSPP_MAX_OBSTACLES)
        return fail(c, "$.obstacles", "%d obstacles, more than NSPP_MAX_OBSTACLES (%d)", sc->n_obstacles,
                    NSPP_MAX_OBSTACLES);
    if (sc->n_movers > NSPP_MAX_MOVERS)
        return fail(c, "$.moving_obstacles", "%d moving obstacles, more than NSPP_MAX_MOVERS (%d)", sc->n_movers,
                    NSPP_MAX_MOVERS);
    if (sc->n_movers + sc->n_robots - 1 > NSPP_MAX_DISKS)
        return fail(c, "$.moving_obstacles", "%d moving obstacles + %d robots exceed NSPP_MAX_DISKS (%d) in a view",
                    sc->n_movers, sc->n_robots, NSPP_MAX_DISKS);

    for (int k = 0; k < sc->faults.n_stalls; k++) {
        int found = 0;
        for (int i = 0; i < sc->n_robots; i++)
            found |= sc->robots[i].priority == sc->faults.stall[k].robot;
        if (!found) {
            snprintf(p, sizeof p, "$.faults.stall[%d].robot", k);
            return fail(c, p, "no robot has priority %d", sc->faults.stall[k].robot);
        }
    }

    for (int k = 0; k < sc->n_movers; k++) {
        const tb_mover_spec *m = &sc->movers[k];
        if (!(m->speed_px_s * sc->tick_s <= TB_MAX_STEP_PX)) {
            snprintf(p, sizeof p, "$.moving_obstacles[%d].speed", k);
            return fail(c, p, "%g px/s moves %g px a tick, more than the %g px a physics step can move a body "
                        "(at tick %g s: at most %g px/s)", m->speed_px_s, m->speed_px_s * sc->tick_s, TB_MAX_STEP_PX,
                        sc->tick_s, TB_MAX_STEP_PX / sc->tick_s);
        }
    }

    for (int k = 0; k < sc->n_obstacles; k++) {
        const tb_obstacle_spec *o = &sc->obstacles[k];
        snprintf(p, sizeof p, "$.obstacles[%d].polygon", k);
        if (o->n < 3)
            return fail(c, p, "expected at least 3 vertices, got %d", o->n);
        if (o->n > NSPP_MAX_POLY_VERTICES)
            return fail(c, p, "%d vertices, more than NSPP_MAX_POLY_VERTICES (%d)", o->n, NSPP_MAX_POLY_VERTICES);
        const nspp_status st = nspp_geom_polygon_validate(o->v, o->n);
        if (st == NSPP_OK)
            continue;
        if (st == NSPP_ERR_CAPACITY)
            return fail(c, p, "too many vertices for NSPP_MAX_POLY_VERTICES (%d)", NSPP_MAX_POLY_VERTICES);
        if (st == NSPP_ERR_RANGE)
            return fail(c, p, "coordinates out of range");
        int collinear = 1;
        for (int i = 2; i < o->n; i++)
            collinear &= nspp_geom_orient(o->v[0], o->v[1], o->v[i]) == 0;
        if (collinear)
            return fail(c, p, "zero area (all vertices on one line)");
        return fail(c, p, "not a simple polygon: edges cross or touch each other (self-intersecting), or a vertex "
                    "repeats");
    }

    for (int i = 0; i < sc->n_robots; i++) {
        const tb_robot_spec *r = &sc->robots[i];
        snprintf(p, sizeof p, "$.robots[%d]", i);
        char pk[300];
        if (!(r->radius_px > 0.0f) || !isfinite(r->radius_px)) {
            snprintf(pk, sizeof pk, "%s.radius", p);
            return fail(c, pk, "expected a positive number, got %g", r->radius_px);
        }
        if (!(r->speed_px_s * sc->tick_s <= TB_MAX_STEP_PX)) {
            snprintf(pk, sizeof pk, "%s.speed", p);
            return fail(c, pk, "%g px/s moves %g px a tick, more than the %g px a physics step can move a body "
                        "(at tick %g s: at most %g px/s)", r->speed_px_s, r->speed_px_s * sc->tick_s, TB_MAX_STEP_PX,
                        sc->tick_s, TB_MAX_STEP_PX / sc->tick_s);
        }
        if (r->round_trips < 0) {
            snprintf(pk, sizeof pk, "%s.round_trips", p);
            return fail(c, pk, "expected a non-negative integer, got %d", r->round_trips);
        }
        if (check_point(c, sc, i, "start", r->start) || check_point(c, sc, i, "goal", r->goal))
            return -1;
        for (int j = 0; j < i; j++) {
            const tb_robot_spec *q = &sc->robots[j];
            if (q->priority == r->priority) {
                snprintf(pk, sizeof pk, "%s.priority", p);
                return fail(c, pk, "%d is already used by $.robots[%d] (priorities must be unique)", r->priority, j);
            }
            const double rr = r->radius_px + q->radius_px;
            if (hypot(r->start.x - q->start.x, r->start.y - q->start.y) < rr) {
                snprintf(pk, sizeof pk, "%s.start", p);
                return fail(c, pk, "overlaps the start of $.robots[%d]", j);
            }
            if (hypot(r->goal.x - q->goal.x, r->goal.y - q->goal.y) < rr) {
                snprintf(pk, sizeof pk, "%s.goal", p);
                return fail(c, pk, "overlaps the goal of $.robots[%d] (both robots could not park)", j);
            }
        }
    }
    /* Last: a start cut off from its goal by the static map (testbed/reach.h). */
    return tb_reach_check(sc, c->err, c->err_len, NULL) ? (c->failed = 1, -1) : 0;
}

int tb_scenario_check(tb_scenario *sc, char *err, size_t err_len)
{
    ctx c = {sc->file, err, err_len, 0};
    return check_semantics(&c, sc) ? 2 : 0;
}

/* What cJSON lets through but a scenario must not hold (RFC 8259 wants UTF-8 text, and
 * a string must not be cut short): bytes that are not well-formed UTF-8, and the escape
 * \u0000 inside a string (cJSON would end the key or value there: "tick\u0000x" would
 * read as "tick"). Returns 0, or -1 with "FILE:LINE:COL: ..." in err. */
static int check_text(const char *text, size_t len, const char *file, char *err, size_t err_len)
{
    const unsigned char *u = (const unsigned char *)text;
    int line = 1, col = 1, in_str = 0;
    for (size_t i = 0; i < len;) {
        unsigned cp;
        const int n = utf8_len(u + i, len - i, &cp);
        if (n == 0) {
            snprintf(err, err_len, "%s:%d:%d: not UTF-8 text (byte 0x%02x)", file, line, col, (unsigned)u[i]);
            one_line(err);
            return -1;
        }
        if (in_str && u[i] == '\\' && i + 1 < len) {
            if (u[i + 1] == 'u' && i + 6 <= len && memcmp(u + i + 2, "0000", 4) == 0) {
                snprintf(err, err_len, "%s:%d:%d: \\u0000 (NUL) in a string: names and values must not hold it",
                         file, line, col);
                one_line(err);
                return -1;
            }
            i += 2; /* the escaped character, whatever it is (\" does not end the string) */
            col += 2;
            continue;
        }
        if (u[i] == '"')
            in_str = !in_str;
        if (u[i] == '\n') {
            line++;
            col = 1;
        } else {
            col++;
        }
        i += (size_t)n;
    }
    return 0;
}

int tb_scenario_parse(const char *text, size_t len, const char *file, tb_scenario *sc, char *err,
                      size_t err_len)
{
    ctx c = {file, err, err_len, 0};
    memset(sc, 0, sizeof *sc);
    if (strlen(file) >= sizeof sc->file) {
        snprintf(err, err_len, "%.200s...: file name longer than %d bytes", file, (int)sizeof sc->file - 1);
        one_line(err);
        return 2;
    }
    snprintf(sc->file, sizeof sc->file, "%s", file);
    if (memchr(text, '\0', len)) {
        snprintf(err, err_len, "%s: not a JSON text (contains a NUL byte)", file);
        one_line(err);
        return 2;
    }
    if (check_text(text, len, file, err, err_len) != 0)
        return 2;
    /* cJSON wants the terminating NUL inside the length when it must be there. */
    char *buf = malloc(len + 1);
    if (!buf) {
        snprintf(err, err_len, "%s: out of memory", file);
        return 2;
    }
    memcpy(buf, text, len);
    buf[len] = '\0';
    const char *end = NULL;
    cJSON *root = cJSON_ParseWithLengthOpts(buf, len + 1, &end, 1);
    if (!root) {
        if (!end || end < buf || end > buf + len)
            end = buf + len;
        int line = 1, col = 1;
        for (const char *q = buf; q < end; q++) {
            if (*q == '\n') {
                line++;
                col = 1;
            } else {
                col++;
            }
        }
        char near[24];
        size_t k = 0;
        for (const char *q = end; *q && *q != '\n' && k < 16; q++)
            near[k++] = *q;
        near[k] = '\0';
        if (len == 0 || end == buf + len)
            snprintf(err, err_len, "%s:%d:%d: JSON syntax error: unexpected end of file", file, line, col);
        else
            snprintf(err, err_len, "%s:%d:%d: JSON syntax error near '%s'", file, line, col, near);
        one_line(err);
        free(buf);
        return 2;
    }
    /* A ROS map world ("world": {"ros_map": ...}, "units": "m"): testbed/rosmap.c
     * rewrites the tree into a px scenario first, and picks the spacing after the checks. */
    if (tb_rosmap_scenario_prepare(root, file, sc, err, err_len)) {
        cJSON_Delete(root);
        free(buf);
        return 2;
    }
    const int r = parse_tree(&c, root, sc);
    cJSON_Delete(root);
    free(buf);
    if (r)
        return 2;
    if (check_semantics(&c, sc))
        return 2;
    return tb_rosmap_scenario_finish(sc, err, err_len);
}

int tb_scenario_load(const char *file, tb_scenario *sc, char *err, size_t err_len)
{
    FILE *f = fopen(file, "rb");
    if (!f) {
        snprintf(err, err_len, "%s: cannot read: %s", file, strerror(errno));
        return 2;
    }
    /* Up to TB_SCENARIO_MAX_BYTES; one byte more (cap is a power of two + 1 at the end)
     * tells a file of exactly the limit from a larger one. */
    size_t cap = 1 << 16, len = 0;
    char *text = malloc(cap);
    for (size_t got; text && (got = fread(text + len, 1, cap - len, f)) > 0;) {
        len += got;
        if (len > TB_SCENARIO_MAX_BYTES) {
            fclose(f);
            free(text);
            snprintf(err, err_len, "%s: larger than %d MiB", file, TB_SCENARIO_MAX_BYTES >> 20);
            one_line(err);
            return 2;
        }
        if (len == cap) {
            char *t = realloc(text, cap = cap < TB_SCENARIO_MAX_BYTES ? 2 * cap : TB_SCENARIO_MAX_BYTES + 1);
            if (!t) {
                free(text);
                text = NULL;
            } else {
                text = t;
            }
        }
    }
    const int rd_err = ferror(f);
    fclose(f);
    if (!text || rd_err) {
        free(text);
        snprintf(err, err_len, "%s: cannot read", file);
        return 2;
    }
    const int r = tb_scenario_parse(text, len, file, sc, err, err_len);
    free(text);
    return r;
}
