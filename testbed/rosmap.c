/* ROS map_server occupancy grids -> testbed floors (see rosmap.h, docs/ros-maps.md). */
#include "rosmap.h"

#include <cJSON.h>
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <png.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include <nspp/config.h>
#include <nspp/geom.h>
#include <nspp/grid.h>
#include <nspp/gvd.h>
#include <nspp/planner.h>

static void one_line(char *s)
{
    for (; *s; s++)
        if ((unsigned char)*s < 0x20 || (unsigned char)*s == 0x7f)
            *s = '?';
}

static int errf(char *err, size_t n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(err, n, fmt, ap);
    va_end(ap);
    one_line(err);
    return 2;
}

/* ------------------------------------------------------------------ YAML subset */

/* The map_server keys: scalars (numbers, bare or quoted strings) and one sequence
 * (origin, flow [a, b, c] or block "- a" lines). Comments (#) and blank lines are
 * skipped; other keys are ignored, as map_server ignores them. */

enum { K_IMAGE, K_RES, K_ORIGIN, K_NEGATE, K_OCC, K_FREE, K_MODE, K_COUNT };
static const char *const YKEYS[K_COUNT] = {"image", "resolution", "origin", "negate",
                                           "occupied_thresh", "free_thresh", "mode"};

static char *trim(char *s)
{
    while (*s == ' ' || *s == '\t')
        s++;
    char *e = s + strlen(s);
    while (e > s && (e[-1] == ' ' || e[-1] == '\t' || e[-1] == '\r'))
        *--e = '\0';
    return s;
}

/* Drop a comment: '#' at the start or after a blank, outside quotes. */
static void strip_comment(char *s)
{
    char q = 0;
    for (char *p = s; *p; p++) {
        if (q) {
            if (*p == q)
                q = 0;
        } else if (*p == '\'' || *p == '"') {
            q = *p;
        } else if (*p == '#' && (p == s || p[-1] == ' ' || p[-1] == '\t')) {
            *p = '\0';
            return;
        }
    }
}

/* Unquote a scalar in place; returns NULL when a quote is not closed. */
static char *unquote(char *s)
{
    const size_t n = strlen(s);
    if (n && (s[0] == '\'' || s[0] == '"')) {
        if (n < 2 || s[n - 1] != s[0])
            return NULL;
        s[n - 1] = '\0';
        return s + 1;
    }
    return s;
}

static int parse_number(const char *s, double *out)
{
    if (!*s)
        return -1;
    char *end;
    errno = 0;
    const double v = strtod(s, &end);
    if (errno || *end || !isfinite(v))
        return -1;
    *out = v;
    return 0;
}

typedef struct yctx {
    const char *file;
    char *err;
    size_t err_len;
} yctx;

static int yfail(yctx *y, int line, const char *key, const char *fmt, ...)
{
    int k = line > 0 ? snprintf(y->err, y->err_len, "%s:%d: %s: ", y->file, line, key)
                     : snprintf(y->err, y->err_len, "%s: %s: ", y->file, key);
    if (k > 0 && (size_t)k < y->err_len) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(y->err + k, y->err_len - (size_t)k, fmt, ap);
        va_end(ap);
    }
    one_line(y->err);
    return 2;
}

static int set_scalar(yctx *y, tb_rosmap *m, int key, int line, char *v)
{
    char shown[48];
    snprintf(shown, sizeof shown, "%.40s%s", v, strlen(v) > 40 ? "..." : "");
    char *u = unquote(v);
    if (!u)
        return yfail(y, line, YKEYS[key], "unclosed quote in '%s'", shown);
    double x;
    switch (key) {
    case K_IMAGE:
        if (!*u)
            return yfail(y, line, "image", "expected an image file name, got an empty value");
        if (strlen(u) >= sizeof m->image)
            return yfail(y, line, "image", "file name longer than %zu characters", sizeof m->image - 1);
        snprintf(m->image, sizeof m->image, "%s", u);
        return 0;
    case K_RES:
        if (parse_number(u, &x) || !(x > 0.0))
            return yfail(y, line, "resolution", "expected a positive number (metres per cell), got '%s'", shown);
        m->resolution_m = x;
        return 0;
    case K_NEGATE:
        if (!strcmp(u, "0") || !strcasecmp(u, "false") || !strcasecmp(u, "no"))
            m->negate = 0;
        else if (!strcmp(u, "1") || !strcasecmp(u, "true") || !strcasecmp(u, "yes"))
            m->negate = 1;
        else
            return yfail(y, line, "negate", "expected 0 or 1 (or true/false), got '%s'", shown);
        return 0;
    case K_OCC:
    case K_FREE:
        if (parse_number(u, &x) || x < 0.0 || x > 1.0)
            return yfail(y, line, YKEYS[key], "expected a probability in [0, 1], got '%s'", shown);
        if (key == K_OCC)
            m->occupied_thresh = x;
        else
            m->free_thresh = x;
        return 0;
    case K_MODE:
        if (!strcmp(u, "trinary"))
            m->mode = TB_ROS_TRINARY;
        else if (!strcmp(u, "scale"))
            m->mode = TB_ROS_SCALE;
        else if (!strcmp(u, "raw"))
            m->mode = TB_ROS_RAW;
        else
            return yfail(y, line, "mode", "expected trinary, scale or raw, got '%s'", shown);
        return 0;
    default:
        return yfail(y, line, YKEYS[key], "expected a sequence [x, y, yaw], got '%s'", shown);
    }
}

static int origin_item(yctx *y, int line, char *it, double *o, int *n)
{
    char shown[48];
    it = trim(it);
    snprintf(shown, sizeof shown, "%.40s", it);
    char *u = unquote(it);
    double x;
    if (*n >= 3)
        return yfail(y, line, "origin", "expected 3 numbers [x, y, yaw], got more");
    if (!u || parse_number(u, &x))
        return yfail(y, line, "origin", "expected a number, got '%s' (item %d)", shown, *n + 1);
    o[(*n)++] = x;
    return 0;
}

int tb_rosmap_parse_yaml(const char *text, size_t len, const char *file, tb_rosmap *m, char *err,
                         size_t err_len)
{
    yctx y = {file, err, err_len};
    memset(m, 0, sizeof *m);
    snprintf(m->yaml, sizeof m->yaml, "%s", file);
    m->mode = TB_ROS_TRINARY;
    int seen[K_COUNT] = {0};
    int n_origin = 0, block_origin = 0, origin_line = 0;
    if (memchr(text, '\0', len))
        return yfail(&y, 0, "(file)", "not a YAML text (contains a NUL byte)");
    char *buf = malloc(len + 1);
    if (!buf)
        return yfail(&y, 0, "(file)", "out of memory");
    memcpy(buf, text, len);
    buf[len] = '\0';
    int line = 0, rc = 0, skipping = 0;
    for (char *p = buf, *next; p && !rc; p = next) {
        next = strchr(p, '\n');
        if (next)
            *next++ = '\0';
        line++;
        strip_comment(p);
        const int indented = *p == ' ' || *p == '\t';
        char *s = trim(p);
        if (!*s || !strcmp(s, "---") || !strcmp(s, "..."))
            continue;
        if (indented || s[0] == '-') {
            if (block_origin && s[0] == '-') {
                rc = origin_item(&y, line, s + 1, m->origin, &n_origin);
                continue;
            }
            if (skipping)
                continue; /* nested content of an ignored key */
            rc = yfail(&y, line, "(line)", "unexpected indented or list line '%.40s'", s);
            break;
        }
        block_origin = 0;
        skipping = 0;
        char *colon = strchr(s, ':');
        if (!colon) {
            rc = yfail(&y, line, "(line)", "expected 'key: value', got '%.40s'", s);
            break;
        }
        *colon = '\0';
        char *key = trim(s), *val = trim(colon + 1);
        int k = 0;
        while (k < K_COUNT && strcmp(YKEYS[k], key))
            k++;
        if (k == K_COUNT) {
            skipping = 1;
            continue;
        }
        if (seen[k]) {
            rc = yfail(&y, line, key, "duplicate key (first on line %d)", seen[k]);
            break;
        }
        seen[k] = line;
        if (k != K_ORIGIN) {
            if (!*val) {
                rc = yfail(&y, line, key, "missing value");
                break;
            }
            rc = set_scalar(&y, m, k, line, val);
            continue;
        }
        origin_line = line;
        if (!*val) {
            block_origin = 1;
            continue;
        }
        if (val[0] != '[' || val[strlen(val) - 1] != ']') {
            rc = yfail(&y, line, "origin", "expected a sequence [x, y, yaw], got '%.40s'", val);
            break;
        }
        val[strlen(val) - 1] = '\0';
        for (char *it = val + 1, *comma; it && !rc; it = comma) {
            comma = strchr(it, ',');
            if (comma)
                *comma++ = '\0';
            if (!*trim(it) && !comma && n_origin == 0)
                break; /* [] */
            rc = origin_item(&y, line, it, m->origin, &n_origin);
        }
    }
    free(buf);
    if (rc)
        return rc;
    /* map_server requires these six keys (mode is optional: trinary). */
    static const int required[] = {K_IMAGE, K_RES, K_ORIGIN, K_NEGATE, K_OCC, K_FREE};
    for (size_t i = 0; i < sizeof required / sizeof required[0]; i++)
        if (!seen[required[i]])
            return yfail(&y, 0, YKEYS[required[i]], "missing (map_server needs image, resolution, origin, negate, "
                                                    "occupied_thresh and free_thresh)");
    if (n_origin != 3)
        return yfail(&y, origin_line, "origin", "expected 3 numbers [x, y, yaw], got %d", n_origin);
    if (m->origin[2] != 0.0)
        return yfail(&y, origin_line, "origin",
                     "yaw %g rad is not supported (only 0: rotate the image and the YAML origin instead)",
                     m->origin[2]);
    if (!(m->free_thresh < m->occupied_thresh))
        return yfail(&y, seen[K_FREE], "free_thresh", "%g is not below occupied_thresh %g", m->free_thresh,
                     m->occupied_thresh);
    return 0;
}

/* ------------------------------------------------------------------ images */

static int read_whole(const char *path, uint8_t **data, size_t *len, char *err, size_t n)
{
    struct stat st;
    if (stat(path, &st) == 0 && !S_ISREG(st.st_mode))
        return errf(err, n, "%s: not a regular file", path);
    FILE *f = fopen(path, "rb");
    if (!f)
        return errf(err, n, "%s: cannot read: %s", path, strerror(errno));
    size_t cap = 1 << 16, l = 0;
    uint8_t *b = malloc(cap);
    for (size_t got; b && (got = fread(b + l, 1, cap - l, f)) > 0;) {
        l += got;
        if (l == cap) {
            if (cap >= (512u << 20)) {
                fclose(f);
                free(b);
                return errf(err, n, "%s: larger than 512 MiB", path);
            }
            uint8_t *t = realloc(b, cap *= 2);
            if (!t)
                free(b);
            b = t;
        }
    }
    const int bad = ferror(f);
    fclose(f);
    if (!b || bad) {
        free(b);
        return errf(err, n, "%s: cannot read", path);
    }
    *data = b;
    *len = l;
    return 0;
}

/* PGM header token: skips blanks and '#' comments; returns 0 and the number. */
static int pgm_token(const uint8_t *d, size_t len, size_t *pos, long *out)
{
    size_t p = *pos;
    for (;;) {
        while (p < len && isspace(d[p]))
            p++;
        if (p < len && d[p] == '#') {
            while (p < len && d[p] != '\n' && d[p] != '\r')
                p++;
            continue;
        }
        break;
    }
    if (p >= len || !isdigit(d[p]))
        return -1;
    long v = 0;
    while (p < len && isdigit(d[p])) {
        v = v * 10 + (d[p] - '0');
        if (v > 100000000L)
            return -1;
        p++;
    }
    *pos = p;
    *out = v;
    return 0;
}

static int check_size(const char *path, long w, long h, char *err, size_t n)
{
    if (w < 1 || h < 1)
        return errf(err, n, "%s: image size %ld x %ld: expected at least 1 x 1", path, w, h);
    if (w > TB_ROS_MAX_SIDE || h > TB_ROS_MAX_SIDE || w * h > TB_ROS_MAX_CELLS)
        return errf(err, n, "%s: image size %ld x %ld: larger than %d x %d or %ld cells", path, w, h,
                    TB_ROS_MAX_SIDE, TB_ROS_MAX_SIDE, TB_ROS_MAX_CELLS);
    return 0;
}

static int read_pgm(const char *path, const uint8_t *d, size_t len, int *w, int *h, uint8_t **gray, char *err,
                    size_t n)
{
    const int ascii = d[1] == '2';
    size_t p = 2;
    long W, H, maxval;
    if (pgm_token(d, len, &p, &W) || pgm_token(d, len, &p, &H))
        return errf(err, n, "%s: PGM header: expected width and height", path);
    if (pgm_token(d, len, &p, &maxval) || maxval < 1 || maxval > 65535)
        return errf(err, n, "%s: PGM header: expected maxval in 1 ... 65535", path);
    if (check_size(path, W, H, err, n))
        return 2;
    if (!ascii) {
        if (p >= len || !isspace(d[p]))
            return errf(err, n, "%s: PGM header: expected one blank after maxval", path);
        p++;
    }
    const size_t cells = (size_t)W * (size_t)H, bps = maxval > 255 ? 2 : 1;
    if (!ascii && len - p < cells * bps)
        return errf(err, n, "%s: PGM data: truncated (%zu of %zu bytes)", path, len - p, cells * bps);
    uint8_t *g = malloc(cells);
    if (!g)
        return errf(err, n, "%s: out of memory", path);
    for (size_t i = 0; i < cells; i++) {
        long v;
        if (ascii) {
            if (pgm_token(d, len, &p, &v)) {
                free(g);
                return errf(err, n, "%s: PGM data: expected %zu samples, got %zu", path, cells, i);
            }
        } else {
            v = bps == 2 ? (d[p + 2 * i] << 8 | d[p + 2 * i + 1]) : d[p + i];
        }
        if (v > maxval) {
            free(g);
            return errf(err, n, "%s: PGM data: sample %ld at pixel %zu above maxval %ld", path, v, i, maxval);
        }
        g[i] = (uint8_t)((v * 255 + maxval / 2) / maxval);
    }
    *w = (int)W;
    *h = (int)H;
    *gray = g;
    return 0;
}

typedef struct png_mem {
    const uint8_t *d;
    size_t len, pos;
} png_mem;

static void png_read_mem(png_structp png, png_bytep out, png_size_t n)
{
    png_mem *m = png_get_io_ptr(png);
    if (m->len - m->pos < n)
        png_error(png, "truncated");
    memcpy(out, m->d + m->pos, n);
    m->pos += n;
}

static void png_err_fn(png_structp png, png_const_charp msg)
{
    char *buf = png_get_error_ptr(png);
    snprintf(buf, 128, "%s", msg);
    png_longjmp(png, 1);
}

static void png_warn_fn(png_structp png, png_const_charp msg)
{
    (void)png;
    (void)msg;
}

static int read_png(const char *path, const uint8_t *d, size_t len, int *w, int *h, uint8_t **gray,
                    uint8_t **alpha, char *err, size_t n)
{
    char pmsg[128] = "";
    png_mem mem = {d, len, 0};
    png_structp png = png_create_read_struct(PNG_LIBPNG_VER_STRING, pmsg, png_err_fn, png_warn_fn);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    uint8_t *row = NULL, *g = NULL, *a = NULL;
    if (!png || !info) {
        png_destroy_read_struct(&png, &info, NULL);
        return errf(err, n, "%s: out of memory", path);
    }
    if (setjmp(png_jmpbuf(png))) {
        png_destroy_read_struct(&png, &info, NULL);
        free(row);
        free(g);
        free(a);
        return errf(err, n, "%s: PNG: %s", path, pmsg[0] ? pmsg : "cannot decode");
    }
    png_set_read_fn(png, &mem, png_read_mem);
    png_read_info(png, info);
    const png_uint_32 W = png_get_image_width(png, info), H = png_get_image_height(png, info);
    if (check_size(path, (long)W, (long)H, err, n)) {
        png_destroy_read_struct(&png, &info, NULL);
        return 2;
    }
    const int ct = png_get_color_type(png, info);
    if (ct == PNG_COLOR_TYPE_PALETTE)
        png_set_palette_to_rgb(png);
    if (ct == PNG_COLOR_TYPE_GRAY && png_get_bit_depth(png, info) < 8)
        png_set_expand_gray_1_2_4_to_8(png);
    if (png_get_valid(png, info, PNG_INFO_tRNS))
        png_set_tRNS_to_alpha(png);
    if (png_get_bit_depth(png, info) == 16)
        png_set_strip_16(png);
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    const int ch = png_get_channels(png, info);
    const size_t rb = png_get_rowbytes(png, info);
    const size_t cells = (size_t)W * H;
    /* Interlaced images need the whole image at once. */
    row = malloc(rb * H);
    g = malloc(cells);
    a = malloc(cells);
    if (!row || !g || !a)
        png_error(png, "out of memory");
    png_bytep *rows = malloc(sizeof(png_bytep) * H);
    if (!rows)
        png_error(png, "out of memory");
    for (png_uint_32 r = 0; r < H; r++)
        rows[r] = row + rb * r;
    png_read_image(png, rows);
    free(rows);
    /* Colour channels averaged (integer mean), alpha kept: map_server's rule. */
    const int has_alpha = ch == 2 || ch == 4, colours = has_alpha ? ch - 1 : ch;
    for (png_uint_32 r = 0; r < H; r++)
        for (png_uint_32 c = 0; c < W; c++) {
            const uint8_t *px = row + rb * r + (size_t)c * (size_t)ch;
            int sum = 0;
            for (int k = 0; k < colours; k++)
                sum += px[k];
            g[(size_t)r * W + c] = (uint8_t)(sum / colours);
            a[(size_t)r * W + c] = has_alpha ? px[ch - 1] : 255;
        }
    png_destroy_read_struct(&png, &info, NULL);
    free(row);
    *w = (int)W;
    *h = (int)H;
    *gray = g;
    *alpha = a;
    return 0;
}

int tb_rosmap_read_image(const char *path, int *w, int *h, uint8_t **gray, uint8_t **alpha, char *err,
                         size_t err_len)
{
    uint8_t *d;
    size_t len;
    *gray = *alpha = NULL;
    if (read_whole(path, &d, &len, err, err_len))
        return 2;
    int rc;
    if (len >= 2 && d[0] == 'P' && (d[1] == '5' || d[1] == '2')) {
        rc = read_pgm(path, d, len, w, h, gray, err, err_len);
        if (!rc) {
            *alpha = malloc((size_t)*w * (size_t)*h);
            if (!*alpha) {
                free(*gray);
                *gray = NULL;
                rc = errf(err, err_len, "%s: out of memory", path);
            } else {
                memset(*alpha, 255, (size_t)*w * (size_t)*h);
            }
        }
    } else if (len >= 8 && !png_sig_cmp(d, 0, 8)) {
        rc = read_png(path, d, len, w, h, gray, alpha, err, err_len);
    } else if (len >= 2 && d[0] == 'P' && d[1] >= '1' && d[1] <= '7') {
        rc = errf(err, err_len, "%s: PNM type P%c is not supported (expected a PGM, P5 or P2, or a PNG)", path, d[1]);
    } else {
        rc = errf(err, err_len, "%s: not a PGM (P5 or P2) or PNG image", path);
    }
    free(d);
    return rc;
}

/* map_server (ROS 1 image_loader, Nav2 map_io): p = (255 - x) / 255, or x / 255 with
 * negate; p > occupied_thresh occupied, p < free_thresh free, otherwise unknown
 * (trinary) or a value between (scale; a pixel that is not opaque is unknown there).
 * raw: x itself is the occupancy value (0 ... 100 percent, else unknown), thresholds
 * and negate unused by map_server; here it is thresholded as p = x / 100. */
int tb_rosmap_classify(const tb_rosmap *m, int gray, int alpha)
{
    double p;
    if (m->mode == TB_ROS_RAW) {
        if (gray > 100)
            return TB_ROS_UNKNOWN;
        p = gray / 100.0;
    } else {
        if (m->mode == TB_ROS_SCALE && alpha < 255)
            return TB_ROS_UNKNOWN;
        p = m->negate ? gray / 255.0 : (255 - gray) / 255.0;
    }
    if (p > m->occupied_thresh)
        return TB_ROS_OCCUPIED;
    if (p < m->free_thresh)
        return TB_ROS_FREE;
    return TB_ROS_UNKNOWN;
}

int tb_rosmap_load(const char *yaml, tb_rosmap *m, char *err, size_t err_len)
{
    uint8_t *text;
    size_t len;
    if (read_whole(yaml, &text, &len, err, err_len)) {
        memset(m, 0, sizeof *m);
        return 2;
    }
    int rc = tb_rosmap_parse_yaml((const char *)text, len, yaml, m, err, err_len);
    free(text);
    if (rc)
        return rc;
    /* image: absolute, or relative to the YAML file's directory. */
    if (m->image[0] != '/') {
        const char *slash = strrchr(yaml, '/');
        if (slash) {
            char full[1100];
            snprintf(full, sizeof full, "%.*s/%s", (int)(slash - yaml), yaml, m->image);
            if (strlen(full) >= sizeof m->image)
                return errf(err, err_len, "%s: image: path longer than %zu characters", yaml, sizeof m->image - 1);
            memcpy(m->image, full, strlen(full) + 1);
        }
    }
    uint8_t *g, *a;
    char ierr[TB_ERR_MAX];
    if (tb_rosmap_read_image(m->image, &m->w, &m->h, &g, &a, ierr, sizeof ierr))
        return errf(err, err_len, "%s: image: %s", yaml, ierr);
    const size_t cells = (size_t)m->w * (size_t)m->h;
    m->cell = malloc(cells);
    if (!m->cell) {
        free(g);
        free(a);
        return errf(err, err_len, "%s: out of memory", yaml);
    }
    for (size_t i = 0; i < cells; i++)
        m->cell[i] = (uint8_t)tb_rosmap_classify(m, g[i], a[i]);
    free(g);
    free(a);
    return 0;
}

void tb_rosmap_free(tb_rosmap *m)
{
    free(m->cell);
    m->cell = NULL;
}

/* ------------------------------------------------------------------ cells -> polygons */

tb_rosmap_opts tb_rosmap_opts_default(void)
{
    tb_rosmap_opts o = {100.0, 2, 1.0, 1};
    return o;
}

typedef struct grid_ws {
    int w, h;
    uint8_t *occ;
    int32_t *lab;   /* occupied: piece label >= 0; free: -1 */
    int32_t *stack;
} grid_ws;

typedef struct bbox {
    int x0, y0, x1, y1; /* inclusive cells */
} bbox;

/* Flood the 4- (or 8-) connected region of cells with lab == from that contain (x, y),
 * setting lab to `to`, keeping to cells where key() agrees (cuts). Returns the size. */
typedef struct cuts {
    const int *xs;  /* vertical cut lines x = xs[i] (between columns xs[i]-1 and xs[i]), sorted */
    int nx;
    const int *ys;
    int ny;
} cuts;

static int band(const int *v, int n, int p)
{
    int b = 0;
    while (b < n && v[b] <= p)
        b++;
    return b;
}

static long flood(grid_ws *g, int x, int y, int32_t from, int32_t to, int conn8, const cuts *ct, bbox *bb)
{
    const int W = g->w, H = g->h;
    long size = 0;
    int sp = 0;
    const int kx = ct ? band(ct->xs, ct->nx, x) : 0, ky = ct ? band(ct->ys, ct->ny, y) : 0;
    g->lab[y * W + x] = to;
    g->stack[sp++] = y * W + x;
    if (bb)
        *bb = (bbox){x, y, x, y};
    while (sp) {
        const int i = g->stack[--sp], cx = i % W, cy = i / W;
        size++;
        if (bb) {
            if (cx < bb->x0) bb->x0 = cx;
            if (cx > bb->x1) bb->x1 = cx;
            if (cy < bb->y0) bb->y0 = cy;
            if (cy > bb->y1) bb->y1 = cy;
        }
        for (int dy = -1; dy <= 1; dy++)
            for (int dx = -1; dx <= 1; dx++) {
                if ((!dx && !dy) || (!conn8 && dx && dy))
                    continue;
                const int nx = cx + dx, ny = cy + dy;
                if (nx < 0 || ny < 0 || nx >= W || ny >= H || g->lab[ny * W + nx] != from)
                    continue;
                if (ct && (band(ct->xs, ct->nx, nx) != kx || band(ct->ys, ct->ny, ny) != ky))
                    continue;
                g->lab[ny * W + nx] = to;
                g->stack[sp++] = ny * W + nx;
            }
    }
    return size;
}

/* A 2 x 2 block with occupied cells on one diagonal only would make a polygon touch
 * itself at the shared corner: one of its free cells becomes occupied (within the
 * one-cell tolerance). Repeats until no such block is left. */
static int fill_pinches(grid_ws *g)
{
    int filled = 0, changed = 1;
    while (changed) {
        changed = 0;
        for (int y = 0; y + 1 < g->h; y++)
            for (int x = 0; x + 1 < g->w; x++) {
                uint8_t *a = &g->occ[y * g->w + x], *b = a + 1, *c = a + g->w, *d = c + 1;
                if (*a && *d && !*b && !*c) {
                    *b = 1;
                    filled++;
                    changed = 1;
                } else if (*b && *c && !*a && !*d) {
                    *a = 1;
                    filled++;
                    changed = 1;
                }
            }
    }
    return filled;
}

typedef struct ring {
    int n, cap;
    nspp_point *v;
} ring;

static int ring_push(ring *r, int x, int y)
{
    if (r->n == r->cap) {
        const int cap = r->cap ? 2 * r->cap : 256;
        nspp_point *t = realloc(r->v, sizeof *t * (size_t)cap);
        if (!t)
            return -1;
        r->v = t;
        r->cap = cap;
    }
    r->v[r->n++] = (nspp_point){x, y};
    return 0;
}

/* Boundary of piece `L` (in bb) as corner points, the piece on the right of the walk
 * (y down). Returns 0, -1 (out of memory), -2 (more than one loop or a pinch: the piece
 * is not a disk). */
static int trace(const grid_ws *g, int32_t L, bbox bb, ring *out)
{
    const int bw = bb.x1 - bb.x0 + 1, bh = bb.y1 - bb.y0 + 1, vw = bw + 1;
    uint8_t *outd = calloc((size_t)vw * (size_t)(bh + 1), 1);
    if (!outd)
        return -1;
    enum { E = 1, S = 2, Wd = 4, N = 8 };
    long edges = 0;
    int sx = -1, sy = -1;
    for (int y = bb.y0; y <= bb.y1; y++)
        for (int x = bb.x0; x <= bb.x1; x++) {
            if (g->lab[y * g->w + x] != L)
                continue;
            const int lx = x - bb.x0, ly = y - bb.y0;
            const int up = y > 0 && g->lab[(y - 1) * g->w + x] == L;
            const int dn = y + 1 < g->h && g->lab[(y + 1) * g->w + x] == L;
            const int lf = x > 0 && g->lab[y * g->w + x - 1] == L;
            const int rt = x + 1 < g->w && g->lab[y * g->w + x + 1] == L;
            if (!up) {
                outd[ly * vw + lx] |= E;
                edges++;
                if (sx < 0) {
                    sx = lx;
                    sy = ly;
                }
            }
            if (!rt) {
                outd[ly * vw + lx + 1] |= S;
                edges++;
            }
            if (!dn) {
                outd[(ly + 1) * vw + lx + 1] |= Wd;
                edges++;
            }
            if (!lf) {
                outd[(ly + 1) * vw + lx] |= N;
                edges++;
            }
        }
    out->n = 0;
    int x = sx, y = sy, prev = 0, rc = 0;
    long walked = 0;
    /* (sx, sy) is the top-left corner of the first cell in scan order: a convex corner. */
    for (;;) {
        uint8_t *o = &outd[y * vw + x];
        if (!*o)
            break;
        if (*o != E && *o != S && *o != Wd && *o != N) {
            rc = -2;
            break;
        }
        const int d = *o;
        *o = 0;
        walked++;
        if (d != prev && ring_push(out, x + bb.x0, y + bb.y0)) {
            rc = -1;
            break;
        }
        prev = d;
        x += d == E ? 1 : d == Wd ? -1 : 0;
        y += d == S ? 1 : d == N ? -1 : 0;
    }
    free(outd);
    if (rc)
        return rc;
    if (walked != edges)
        return -2;
    /* The walk started with E at the start vertex; if it also ends with E the start is
     * not a corner. It ends with N (convex top-left corner), so it is. */
    return 0;
}

/* Conservative simplification: a chord replaces a run of corners when every skipped
 * corner lies on the piece's side of it (the polygon only grows) within tol cells. */
static int chord_ok(const nspp_point *v, int n, int i, int j, double tol)
{
    const nspp_point a = v[i % n], b = v[j % n];
    const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
    if (len2 == 0.0)
        return 0;
    for (int k = i + 1; k < j; k++) {
        const nspp_point p = v[k % n];
        const double cr = dx * (p.y - a.y) - dy * (p.x - a.x);
        if (cr < 0.0 || cr * cr > tol * tol * len2)
            return 0;
    }
    return 1;
}

static int simplify(const ring *in, double tol, ring *out)
{
    const int n = in->n;
    out->n = 0;
    for (int i = 0; i < n;) {
        if (ring_push(out, in->v[i].x, in->v[i].y))
            return -1;
        int j = i + 1;
        while (j + 1 <= n && j + 1 - i <= 96 && chord_ok(in->v, n, i, j + 1, tol))
            j++;
        i = j;
    }
    /* Drop corners left on a straight line. */
    for (int k = 0; out->n > 3 && k < out->n;) {
        const nspp_point a = out->v[(k + out->n - 1) % out->n], b = out->v[k], c = out->v[(k + 1) % out->n];
        if (nspp_geom_orient(a, b, c) == 0) {
            memmove(&out->v[k], &out->v[k + 1], sizeof(nspp_point) * (size_t)(out->n - k - 1));
            out->n--;
            k = k ? k - 1 : 0;
        } else {
            k++;
        }
    }
    return 0;
}

static int floor_push(tb_rosfloor *f, const ring *r, double s)
{
    if (f->n == f->cap) {
        const int cap = f->cap ? 2 * f->cap : 64;
        tb_obstacle_spec *t = realloc(f->poly, sizeof *t * (size_t)cap);
        if (!t)
            return -1;
        f->poly = t;
        f->cap = cap;
    }
    tb_obstacle_spec *o = &f->poly[f->n++];
    o->n = r->n;
    for (int k = 0; k < r->n; k++) {
        o->v[k].x = (int32_t)lround(r->v[k].x * s);
        o->v[k].y = (int32_t)lround(r->v[k].y * s);
    }
    return 0;
}

typedef struct piece {
    int32_t lab;
    bbox bb;
} piece;

/* Appends `p` to the growing work list; false when out of memory (the list is kept). */
static bool push_piece(piece **work, int *n, int *cap, piece p)
{
    if (*n == *cap) {
        const int ncap = *cap ? 2 * *cap : 256;
        piece *t = realloc(*work, sizeof *t * (size_t)ncap);
        if (!t)
            return false;
        *work = t;
        *cap = ncap;
    }
    (*work)[(*n)++] = p;
    return true;
}

/* The sub-piece of label `c` at (x, y) bounded by the cuts `ct`, flooded and given the
 * next fresh label (returned, *n_lab advanced); its bounding box in *bb. */
static int32_t split_off(grid_ws *g, int x, int y, int32_t c, const cuts *ct, int *n_lab, bbox *bb)
{
    flood(g, x, y, c, -5, 0, ct, bb);
    /* -5 marks this sub-piece; give it a fresh label. */
    const int32_t nl = (*n_lab)++;
    for (int yy = bb->y0; yy <= bb->y1; yy++)
        for (int xx = bb->x0; xx <= bb->x1; xx++)
            if (g->lab[yy * g->w + xx] == -5)
                g->lab[yy * g->w + xx] = nl;
    return nl;
}

/* Walls of piece `comp` a cut line crosses (runs of severed pairs), or -1 when the line
 * does not pass through hole `hl` (no pair of its cells across the line). */
static int line_cost(const grid_ws *g, const int32_t *flab, int32_t comp, int32_t hl, int vertical, int pos, bbox cb)
{
    int runs = 0, in = 0, stabs = 0;
    const int lo = vertical ? cb.y0 : cb.x0, hi = vertical ? cb.y1 : cb.x1;
    for (int t = lo; t <= hi; t++) {
        const int a = vertical ? t * g->w + pos - 1 : (pos - 1) * g->w + t;
        const int b = vertical ? t * g->w + pos : pos * g->w + t;
        stabs |= flab[a] == hl && flab[b] == hl;
        const int cut = g->lab[a] == comp && g->lab[b] == comp;
        runs += cut && !in;
        in = cut;
    }
    return stabs ? runs : -1;
}

/* Per hole (label -10 - h), its widest run of cells along one axis: the lines of lab
 * (n_outer of them, n_inner cells each; cell (o, i) at lab[o * outer_stride + i *
 * inner_stride]) are scanned and the longest run of one hole label is kept in
 * hrow[12 * h + slot ...] as (line, first cell, length). */
static void widest_runs(const int32_t *lab, int n_outer, int n_inner, int outer_stride, int inner_stride,
                        int *hrow, int slot)
{
    for (int o = 0; o < n_outer; o++)
        for (int i = 0; i < n_inner;) {
            const int32_t l = lab[o * outer_stride + i * inner_stride];
            int e = i;
            while (e < n_inner && lab[o * outer_stride + e * inner_stride] == l)
                e++;
            if (l <= -10 && e - i > hrow[12 * (-10 - l) + slot + 2]) {
                int *hr = &hrow[12 * (-10 - l) + slot];
                hr[0] = o;
                hr[1] = i;
                hr[2] = e - i;
            }
            i = e;
        }
}

int tb_rosmap_polygons(const tb_rosmap *m, const tb_rosmap_opts *opts, tb_rosfloor *f, char *err, size_t err_len)
{
    memset(f, 0, sizeof *f);
    const double s = m->resolution_m * opts->px_per_m;
    f->cell_px = s;
    /* Crop: the free cells' bounding box and one cell around it. */
    int x0 = m->w, y0 = m->h, x1 = -1, y1 = -1;
    for (int y = 0; y < m->h; y++)
        for (int x = 0; x < m->w; x++)
            if (m->cell[y * m->w + x] == TB_ROS_FREE) {
                if (x < x0) x0 = x;
                if (x > x1) x1 = x;
                if (y < y0) y0 = y;
                if (y > y1) y1 = y;
            }
    if (x1 < 0)
        return errf(err, err_len, "%s: image: no free cell (with these thresholds every cell is occupied or unknown)",
                    m->yaml);
    if (opts->crop) {
        x0 = x0 > 0 ? x0 - 1 : 0;
        y0 = y0 > 0 ? y0 - 1 : 0;
        x1 = x1 + 1 < m->w ? x1 + 1 : m->w - 1;
        y1 = y1 + 1 < m->h ? y1 + 1 : m->h - 1;
    } else {
        x0 = y0 = 0;
        x1 = m->w - 1;
        y1 = m->h - 1;
    }
    grid_ws g = {x1 - x0 + 1, y1 - y0 + 1, NULL, NULL, NULL};
    const size_t cells = (size_t)g.w * (size_t)g.h;
    f->crop_x0 = x0;
    f->crop_y0 = y0;
    f->crop_w = g.w;
    f->crop_h = g.h;
    f->width_px = (int)lround(g.w * s);
    f->height_px = (int)lround(g.h * s);
    g.occ = malloc(cells);
    g.lab = malloc(sizeof(int32_t) * cells);
    g.stack = malloc(sizeof(int32_t) * cells);
    f->dropped = calloc(cells, 1);
    ring tr = {0}, sr = {0};
    piece *work = NULL;
    int *xs = NULL, *ys = NULL, *lcomp = NULL, *lvert = NULL, *lpos = NULL;
    int rc = 0;
    if (!g.occ || !g.lab || !g.stack || !f->dropped) {
        rc = errf(err, err_len, "%s: out of memory", m->yaml);
        goto done;
    }
    for (int y = 0; y < g.h; y++)
        for (int x = 0; x < g.w; x++)
            g.occ[y * g.w + x] = m->cell[(y + y0) * m->w + x + x0] != TB_ROS_FREE;

    /* Specks: 8-connected occupied groups of at most speck_cells cells are dropped. */
    for (size_t i = 0; i < cells; i++)
        g.lab[i] = g.occ[i] ? -2 : -1;
    if (opts->speck_cells > 0)
        for (size_t i = 0; i < cells; i++) {
            if (g.lab[i] != -2)
                continue;
            const long n = flood(&g, (int)(i % (size_t)g.w), (int)(i / (size_t)g.w), -2, -3, 1, NULL, NULL);
            if (n > opts->speck_cells)
                continue;
            /* Mark that group dropped: flood it once more from i (-3 -> -4). */
            flood(&g, (int)(i % (size_t)g.w), (int)(i / (size_t)g.w), -3, -4, 1, NULL, NULL);
            f->specks++;
            f->speck_cells += (int)n;
        }
    for (size_t i = 0; i < cells; i++)
        if (g.lab[i] == -4) {
            g.occ[i] = 0;
            f->dropped[i] = 1;
        }
    f->filled = fill_pinches(&g);

    /* Free regions (4-connected): those touching the crop's border open to the world's
     * edge; the others are holes of the occupied piece around them. One-cell holes are
     * filled (no robot fits; within the tolerance). */
    for (size_t i = 0; i < cells; i++)
        g.lab[i] = g.occ[i] ? -1 : -2;
    int n_free = 0, free_cap = 0;
    int *hrow = NULL; /* per region: best row run (y, x, len), best column run (x, y, len), first cell, open, bbox */
    for (size_t i = 0; i < cells; i++) {
        if (g.lab[i] != -2)
            continue;
        bbox bb;
        const long n = flood(&g, (int)(i % (size_t)g.w), (int)(i / (size_t)g.w), -2, -10 - n_free, 0, NULL, &bb);
        const int open = bb.x0 == 0 || bb.y0 == 0 || bb.x1 == g.w - 1 || bb.y1 == g.h - 1;
        if (n_free == free_cap) {
            free_cap = free_cap ? 2 * free_cap : 256;
            int *t = realloc(hrow, sizeof(int) * 12 * (size_t)free_cap);
            if (!t) {
                free(hrow);
                rc = errf(err, err_len, "%s: out of memory", m->yaml);
                goto done;
            }
            hrow = t;
        }
        int *hr = &hrow[12 * n_free];
        memset(hr, 0, sizeof(int) * 12);
        hr[8] = bb.x0;
        hr[9] = bb.y0;
        hr[10] = bb.x1;
        hr[11] = bb.y1;
        hr[6] = (int)i;
        hr[7] = open;
        if (!open && n == 1) {
            g.occ[i] = 1;
            g.lab[i] = -1;
            f->filled++;
            hr[7] = 2; /* filled */
        }
        n_free++;
    }
    /* Hole cut lines: per hole, a line through the middle of its widest run (vertical
     * line across a row run, horizontal across a column run), on the piece around it,
     * unless one of that piece's lines already crosses the hole. Both pieces of every
     * crossing are then hole-free (each lies in one cell of its lines' arrangement). */
    int32_t *flab = malloc(sizeof(int32_t) * cells);
    if (!flab || !hrow) {
        free(flab);
        free(hrow);
        rc = errf(err, err_len, "%s: out of memory", m->yaml);
        goto done;
    }
    memcpy(flab, g.lab, sizeof(int32_t) * cells);
    widest_runs(flab, g.h, g.w, g.w, 1, hrow, 0);  /* rows: y, x, length */
    widest_runs(flab, g.w, g.h, 1, g.w, hrow, 3);  /* columns: x, y, length */
    /* Occupied pieces (4-connected). */
    for (size_t i = 0; i < cells; i++)
        g.lab[i] = g.occ[i] ? -2 : -1;
    int n_lab = 0, work_n = 0, work_cap = 0;
    bbox *lbb = NULL;
    for (size_t i = 0; i < cells; i++) {
        if (g.lab[i] != -2)
            continue;
        bbox bb;
        flood(&g, (int)(i % (size_t)g.w), (int)(i / (size_t)g.w), -2, n_lab, 0, NULL, &bb);
        bbox *t = realloc(lbb, sizeof *t * (size_t)(n_lab + 1));
        if (!t) {
            free(lbb);
            free(flab);
            free(hrow);
            rc = errf(err, err_len, "%s: out of memory", m->yaml);
            goto done;
        }
        lbb = t;
        lbb[n_lab++] = bb;
    }
    int n_lines = 0;
    lcomp = malloc(sizeof(int) * (size_t)(n_free + 1));
    lvert = malloc(sizeof(int) * (size_t)(n_free + 1));
    lpos = malloc(sizeof(int) * (size_t)(n_free + 1));
    if (!lcomp || !lvert || !lpos) {
        free(lbb);
        free(flab);
        free(hrow);
        rc = errf(err, err_len, "%s: out of memory", m->yaml);
        goto done;
    }
    for (int h = 0; h < n_free; h++) {
        const int *hr = &hrow[12 * h];
        const int32_t hl = -10 - h;
        if (hr[7])
            continue; /* open to the world's edge, or filled */
        /* The first cell in scan order is in the hole's top row: the cell above it is
         * occupied and belongs to the piece around the hole (islands lie lower). */
        const int cx = hr[6] % g.w, cy = hr[6] / g.w;
        const int comp = g.lab[(cy - 1) * g.w + cx];
        int stabbed = 0;
        for (int k = 0; k < n_lines && !stabbed; k++) {
            if (lcomp[k] != comp)
                continue;
            const int p = lpos[k];
            if (lvert[k]) {
                for (int y = 0; y < g.h && !stabbed; y++)
                    stabbed = flab[y * g.w + p - 1] == hl && flab[y * g.w + p] == hl;
            } else {
                for (int x = 0; x < g.w && !stabbed; x++)
                    stabbed = flab[(p - 1) * g.w + x] == hl && flab[p * g.w + x] == hl;
            }
        }
        if (stabbed)
            continue;
        /* Of the lines through the hole, the one crossing the fewest walls of its piece:
         * each crossing leaves two corners in the middle of a wall, whose sites crowd the
         * free space beside it (a narrow corridor there could lose its GVD). Ties: the
         * one nearest the hole's middle. */
        const bbox hb = {hr[8], hr[9], hr[10], hr[11]}, cb = lbb[comp];
        int best_cost = -1, best_v = 1, best_p = 0;
        double best_mid = 0.0;
        for (int v = 1; v >= 0; v--) {
            const int lo = v ? hb.x0 + 1 : hb.y0 + 1, hi = v ? hb.x1 : hb.y1;
            const int step = (hi - lo) / 128 + 1;
            for (int q = lo; q <= hi; q += step) {
                const int cost = line_cost(&g, flab, comp, hl, v, q, cb);
                const double mid = fabs(q - 0.5 * (lo + hi));
                if (cost >= 0 && (best_cost < 0 || cost < best_cost || (cost == best_cost && mid < best_mid))) {
                    best_cost = cost;
                    best_v = v;
                    best_p = q;
                    best_mid = mid;
                }
            }
        }
        if (best_cost < 0)
            continue; /* no pair of hole cells across any line: cannot happen after the 1-cell fills */
        lcomp[n_lines] = comp;
        lvert[n_lines] = best_v;
        lpos[n_lines] = best_p;
        n_lines++;
    }
    free(flab);
    free(hrow);
    xs = malloc(sizeof(int) * (size_t)(n_lines + 1));
    ys = malloc(sizeof(int) * (size_t)(n_lines + 1));
    if (!xs || !ys) {
        free(lbb);
        rc = errf(err, err_len, "%s: out of memory", m->yaml);
        goto done;
    }
    /* Cut every piece that has lines; queue every resulting piece. */
    const int n_comp = n_lab;
    for (int c = 0; c < n_comp; c++) {
        int nx = 0, ny = 0;
        for (int k = 0; k < n_lines; k++)
            if (lcomp[k] == c) {
                int *v = lvert[k] ? xs : ys, *nn = lvert[k] ? &nx : &ny, q = (*nn)++;
                while (q > 0 && v[q - 1] > lpos[k]) {
                    v[q] = v[q - 1];
                    q--;
                }
                v[q] = lpos[k];
            }
        f->cuts += nx + ny;
        const bbox cb = lbb[c];
        if (nx + ny == 0) {
            if (!push_piece(&work, &work_n, &work_cap, (piece){c, cb})) {
                free(lbb);
                rc = errf(err, err_len, "%s: out of memory", m->yaml);
                goto done;
            }
            continue;
        }
        const cuts ct = {xs, nx, ys, ny};
        for (int y = cb.y0; y <= cb.y1; y++)
            for (int x = cb.x0; x <= cb.x1; x++) {
                if (g.lab[y * g.w + x] != c)
                    continue;
                bbox bb;
                const int32_t nl = split_off(&g, x, y, c, &ct, &n_lab, &bb);
                if (!push_piece(&work, &work_n, &work_cap, (piece){nl, bb})) {
                    free(lbb);
                    rc = errf(err, err_len, "%s: out of memory", m->yaml);
                    goto done;
                }
            }
    }
    free(lbb);

    /* Each piece: trace, simplify; more than NSPP_MAX_POLY_VERTICES -> cut in two
     * across the middle of its longer side, and queue both halves. */
    while (work_n > 0) {
        const piece pc = work[--work_n];
        const int t = trace(&g, pc.lab, pc.bb, &tr);
        if (t == -1 || simplify(&tr, opts->tol_cells, &sr)) {
            rc = errf(err, err_len, "%s: out of memory", m->yaml);
            goto done;
        }
        if (t == -2) {
            rc = errf(err, err_len, "%s: internal: piece at cell (%d, %d) is not hole-free after its cuts", m->yaml,
                      pc.bb.x0 + x0, pc.bb.y0 + y0);
            goto done;
        }
        ring *use = &sr;
        if (sr.n <= NSPP_MAX_POLY_VERTICES) {
            tb_obstacle_spec tmp;
            tmp.n = sr.n;
            for (int k = 0; k < sr.n; k++)
                tmp.v[k] = (nspp_point){(int32_t)lround(sr.v[k].x * s), (int32_t)lround(sr.v[k].y * s)};
            if (nspp_geom_polygon_validate(tmp.v, tmp.n) != NSPP_OK)
                use = &tr; /* the chords crossed: keep the exact staircase */
        }
        if (use->n <= NSPP_MAX_POLY_VERTICES) {
            tb_obstacle_spec tmp;
            tmp.n = use->n;
            for (int k = 0; k < use->n; k++)
                tmp.v[k] = (nspp_point){(int32_t)lround(use->v[k].x * s), (int32_t)lround(use->v[k].y * s)};
            if (nspp_geom_polygon_validate(tmp.v, tmp.n) != NSPP_OK) {
                rc = errf(err, err_len, "%s: internal: polygon of the piece at cell (%d, %d) is not simple", m->yaml,
                          pc.bb.x0 + x0, pc.bb.y0 + y0);
                goto done;
            }
            if (floor_push(f, use, s)) {
                rc = errf(err, err_len, "%s: out of memory", m->yaml);
                goto done;
            }
            continue;
        }
        const int bw = pc.bb.x1 - pc.bb.x0 + 1, bh = pc.bb.y1 - pc.bb.y0 + 1;
        int cx = 0, cy = 0;
        cuts ct = {NULL, 0, NULL, 0};
        if (bw >= bh) {
            cx = pc.bb.x0 + bw / 2;
            ct.xs = &cx;
            ct.nx = 1;
        } else {
            cy = pc.bb.y0 + bh / 2;
            ct.ys = &cy;
            ct.ny = 1;
        }
        f->cuts++;
        for (int y = pc.bb.y0; y <= pc.bb.y1; y++)
            for (int x = pc.bb.x0; x <= pc.bb.x1; x++) {
                if (g.lab[y * g.w + x] != pc.lab)
                    continue;
                bbox bb;
                const int32_t nl = split_off(&g, x, y, pc.lab, &ct, &n_lab, &bb);
                if (!push_piece(&work, &work_n, &work_cap, (piece){nl, bb})) {
                    rc = errf(err, err_len, "%s: out of memory", m->yaml);
                    goto done;
                }
            }
    }
    for (size_t i = 0; i < cells; i++) {
        f->free_cells += !g.occ[i];
        f->occupied_cells += g.occ[i];
    }
    f->occ = g.occ;
    g.occ = NULL;
done:
    free(g.occ);
    free(g.lab);
    free(g.stack);
    free(tr.v);
    free(sr.v);
    free(work);
    free(xs);
    free(ys);
    free(lcomp);
    free(lvert);
    free(lpos);
    if (rc)
        tb_rosfloor_free(f);
    return rc;
}

void tb_rosfloor_free(tb_rosfloor *f)
{
    free(f->poly);
    free(f->occ);
    free(f->dropped);
    f->poly = NULL;
    f->occ = f->dropped = NULL;
    f->n = f->cap = 0;
}

void tb_rosfloor_to_px(const tb_rosmap *m, const tb_rosfloor *f, double px_per_m, double xm, double ym, double *xp,
                       double *yp)
{
    /* Map frame: origin = lower-left corner of the image's bottom row, y up. px: the
     * cropped image's top-left corner, y down. */
    const double col = (xm - m->origin[0]) / m->resolution_m - f->crop_x0;
    const double row = (m->h - (ym - m->origin[1]) / m->resolution_m) - f->crop_y0;
    *xp = col * m->resolution_m * px_per_m;
    *yp = row * m->resolution_m * px_per_m;
}

/* ------------------------------------------------------------------ scenario hook */

static int sfail(char *err, size_t n, const char *file, const char *path, const char *fmt, ...)
{
    int k = snprintf(err, n, "%s: %s: ", file, path);
    if (k > 0 && (size_t)k < n) {
        va_list ap;
        va_start(ap, fmt);
        vsnprintf(err + k, n - (size_t)k, fmt, ap);
        va_end(ap);
    }
    one_line(err);
    return 2;
}

static cJSON *jget(cJSON *o, const char *k)
{
    return cJSON_IsObject(o) ? cJSON_GetObjectItemCaseSensitive(o, k) : NULL;
}

static void jscale(cJSON *o, const char *k, double f)
{
    cJSON *v = jget(o, k);
    if (cJSON_IsNumber(v))
        cJSON_SetNumberHelper(v, v->valuedouble * f);
}

/* A point [x, y] in map metres -> px (rounded when `integer`); other shapes are left for
 * the loader to report. */
static void jpoint(cJSON *pt, const tb_rosmap *m, const tb_rosfloor *f, double ppm, int integer)
{
    if (!cJSON_IsArray(pt) || cJSON_GetArraySize(pt) != 2)
        return;
    cJSON *a = cJSON_GetArrayItem(pt, 0), *b = cJSON_GetArrayItem(pt, 1);
    if (!cJSON_IsNumber(a) || !cJSON_IsNumber(b) || !isfinite(a->valuedouble) || !isfinite(b->valuedouble))
        return;
    double x, y;
    tb_rosfloor_to_px(m, f, ppm, a->valuedouble, b->valuedouble, &x, &y);
    cJSON_SetNumberHelper(a, integer ? (double)lround(x) : x);
    cJSON_SetNumberHelper(b, integer ? (double)lround(y) : y);
}

static void jpoints(cJSON *arr, const tb_rosmap *m, const tb_rosfloor *f, double ppm)
{
    if (!cJSON_IsArray(arr))
        return;
    for (cJSON *it = arr->child; it; it = it->next)
        jpoint(it, m, f, ppm, 1);
}

/* Smallest grid cell (px, >= the default) whose grid fits NSPP_GRID_MAX_CELLS. */
static int fit_cell(int w, int h)
{
    int c = NSPP_GRID_DEFAULT_CELL_PX;
    while ((long)((w + c - 1) / c) * (long)((h + c - 1) / c) > NSPP_GRID_MAX_CELLS)
        c++;
    return c;
}

static const char *const K_ROSWORLD[] = {"ros_map", "px_per_m", "speck_cells", NULL};

int tb_rosmap_scenario_prepare(void *root_, const char *file, tb_scenario *sc, char *err, size_t err_len)
{
    cJSON *root = root_;
    if (!cJSON_IsObject(root))
        return 0;
    cJSON *world = jget(root, "world"), *units = jget(root, "units");
    cJSON *ros = jget(world, "ros_map");
    int metres = 0;
    if (units) {
        if (!cJSON_IsString(units) || (strcmp(units->valuestring, "m") && strcmp(units->valuestring, "px")))
            return sfail(err, err_len, file, "$.units", "expected \"m\" (metres in the map frame) or \"px\"");
        metres = !strcmp(units->valuestring, "m");
        if (metres && !ros)
            return sfail(err, err_len, file, "$.units", "\"m\" needs a map frame: give \"world\": {\"ros_map\": ...}");
    }
    if (!ros) {
        cJSON_DeleteItemFromObjectCaseSensitive(root, "units");
        return 0;
    }
    for (cJSON *it = world->child; it; it = it->next) {
        int ok = 0;
        for (int k = 0; K_ROSWORLD[k]; k++)
            ok |= !strcmp(it->string, K_ROSWORLD[k]);
        char p[128];
        snprintf(p, sizeof p, "$.world.%.60s", it->string);
        if (!ok && (!strcmp(it->string, "width") || !strcmp(it->string, "height") || !strcmp(it->string, "shape")))
            return sfail(err, err_len, file, p, "not with ros_map (the map gives the world's size and shape)");
        if (!ok)
            return sfail(err, err_len, file, p, "unknown field (fields here with ros_map: ros_map, px_per_m, speck_cells)");
    }
    if (!cJSON_IsString(ros) || !ros->valuestring[0])
        return sfail(err, err_len, file, "$.world.ros_map", "expected the map's YAML file name (a string)");
    tb_rosmap_opts o = tb_rosmap_opts_default();
    cJSON *ppm = jget(world, "px_per_m"), *spk = jget(world, "speck_cells");
    if (ppm) {
        if (!cJSON_IsNumber(ppm) || !(ppm->valuedouble >= 1.0) || !(ppm->valuedouble <= 10000.0))
            return sfail(err, err_len, file, "$.world.px_per_m", "expected a number in 1 ... 10000 (px per metre)");
        o.px_per_m = ppm->valuedouble;
    }
    if (spk) {
        if (!cJSON_IsNumber(spk) || spk->valuedouble != floor(spk->valuedouble) || spk->valuedouble < 0 ||
            spk->valuedouble > 1000000)
            return sfail(err, err_len, file, "$.world.speck_cells", "expected an integer in 0 ... 1000000");
        o.speck_cells = (int)spk->valuedouble;
    }
    /* The YAML path is relative to the scenario file. */
    char yaml[768];
    const char *slash = strrchr(file, '/');
    if (ros->valuestring[0] != '/' && slash)
        snprintf(yaml, sizeof yaml, "%.*s/%s", (int)(slash - file), file, ros->valuestring);
    else
        snprintf(yaml, sizeof yaml, "%s", ros->valuestring);
    tb_rosmap m;
    tb_rosfloor f;
    char e2[TB_ERR_MAX];
    if (tb_rosmap_load(yaml, &m, e2, sizeof e2)) {
        tb_rosmap_free(&m);
        return sfail(err, err_len, file, "$.world.ros_map", "%s", e2);
    }
    if (tb_rosmap_polygons(&m, &o, &f, e2, sizeof e2)) {
        tb_rosmap_free(&m);
        return sfail(err, err_len, file, "$.world.ros_map", "%s", e2);
    }
    cJSON *obs = jget(root, "obstacles");
    const int own = cJSON_IsArray(obs) ? cJSON_GetArraySize(obs) : 0;
    int rc = 0;
    if (f.n + own > NSPP_MAX_OBSTACLES) {
        rc = sfail(err, err_len, file, "$.world.ros_map",
                   "%s converts to %d polygons (+%d in $.obstacles), more than NSPP_MAX_OBSTACLES (%d) "
                   "(%d x %d cells at %.3g m, %d hole and vertex cuts)",
                   yaml, f.n, own, NSPP_MAX_OBSTACLES, f.crop_w, f.crop_h, m.resolution_m, f.cuts);
        goto out;
    }
    if (f.width_px > TB_WORLD_MAX_PX || f.height_px > TB_WORLD_MAX_PX) {
        rc = sfail(err, err_len, file, "$.world.px_per_m", "%d x %d px world, larger than %d px a side", f.width_px,
                   f.height_px, TB_WORLD_MAX_PX);
        goto out;
    }
    if (metres) {
        const double k = o.px_per_m;
        cJSON *arr = jget(root, "robots");
        for (cJSON *r = cJSON_IsArray(arr) ? arr->child : NULL; r; r = r->next) {
            jpoint(jget(r, "start"), &m, &f, k, 0);
            jpoint(jget(r, "goal"), &m, &f, k, 0);
            jscale(r, "radius", k);
            jscale(r, "speed", k);
            jscale(r, "heading", -1.0); /* counter-clockwise, y up -> the picture's y down */
        }
        arr = jget(root, "moving_obstacles");
        for (cJSON *r = cJSON_IsArray(arr) ? arr->child : NULL; r; r = r->next) {
            jscale(r, "radius", k);
            jscale(r, "speed", k);
            jpoints(jget(r, "path"), &m, &f, k);
        }
        for (cJSON *r = cJSON_IsArray(obs) ? obs->child : NULL; r; r = r->next)
            jpoints(jget(r, "polygon"), &m, &f, k);
        cJSON *ns = jget(root, "nspp");
        jscale(ns, "margin", k);
        jscale(ns, "edge_spacing", k);
        jscale(ns, "boundary_spacing", k);
        jscale(ns, "window", k);
        jscale(ns, "site_offset", k);
        cJSON *cell = jget(ns, "cell");
        if (cJSON_IsNumber(cell)) {
            const double c = cell->valuedouble * k;
            cJSON_SetNumberHelper(cell, c >= 1.0 ? (double)lround(c) : c);
        }
    }
    cJSON_DeleteItemFromObjectCaseSensitive(root, "units");
    /* The rest of the loader reads a px scenario. */
    cJSON *nw = cJSON_CreateObject();
    cJSON_AddNumberToObject(nw, "width", f.width_px);
    cJSON_AddNumberToObject(nw, "height", f.height_px);
    cJSON_ReplaceItemInObjectCaseSensitive(root, "world", nw);
    if (!cJSON_IsArray(obs)) {
        if (!obs) {
            obs = cJSON_AddArrayToObject(root, "obstacles");
        } else {
            rc = sfail(err, err_len, file, "$.obstacles", "expected an array");
            goto out;
        }
    }
    for (int i = 0; i < f.n; i++) {
        cJSON *o1 = cJSON_CreateObject(), *poly = cJSON_AddArrayToObject(o1, "polygon");
        for (int k = 0; k < f.poly[i].n; k++) {
            const int xy[2] = {f.poly[i].v[k].x, f.poly[i].v[k].y};
            cJSON_AddItemToArray(poly, cJSON_CreateIntArray(xy, 2));
        }
        cJSON_AddItemToArray(obs, o1);
    }
    cJSON *ns = jget(root, "nspp");
    if (!ns) {
        ns = cJSON_AddObjectToObject(root, "nspp");
    }
    if (cJSON_IsObject(ns) && !jget(ns, "cell"))
        cJSON_AddNumberToObject(ns, "cell", fit_cell(f.width_px, f.height_px));
    sc->import.ros = 1;
    snprintf(sc->import.map, sizeof sc->import.map, "%.255s", yaml);
    sc->import.px_per_m = (float)o.px_per_m;
    sc->import.polygons = f.n;
    sc->import.specks = f.specks;
    sc->import.speck_cells = f.speck_cells;
    sc->import.filled = f.filled;
    sc->import.cuts = f.cuts;
out:
    tb_rosfloor_free(&f);
    tb_rosmap_free(&m);
    return rc;
}

/* ------------------------------------------------------------------ GVD connectivity */

typedef struct floor_planner {
    nspp_polygon *polys;
    nspp_map map;
    nspp_planner *p;
} floor_planner;

static float max_radius(const tb_scenario *sc)
{
    float r = 0.0f;
    for (int i = 0; i < sc->n_robots; i++)
        if (sc->robots[i].radius_px > r)
            r = sc->robots[i].radius_px;
    return r > 0.0f ? r : 20.0f;
}

static nspp_status fp_init(floor_planner *fp, const tb_scenario *sc, float radius, float es, float bs)
{
    memset(fp, 0, sizeof *fp);
    fp->polys = calloc((size_t)(sc->n_obstacles + 1), sizeof *fp->polys);
    fp->p = malloc(sizeof *fp->p);
    if (!fp->polys || !fp->p)
        return NSPP_ERR_CAPACITY;
    for (int k = 0; k < sc->n_obstacles; k++) {
        fp->polys[k].v = sc->obstacles[k].v;
        fp->polys[k].n = sc->obstacles[k].n;
    }
    fp->map.bounds = (nspp_rect){0, 0, sc->width_px, sc->height_px};
    fp->map.shape = sc->circle ? NSPP_WORLD_CIRCLE : NSPP_WORLD_RECT;
    fp->map.obstacles = fp->polys;
    fp->map.n_obstacles = sc->n_obstacles;
    nspp_planner_def d = nspp_planner_def_default();
    d.radius_px = radius;
    d.margin_px = sc->nspp.margin_px;
    d.cell_px = sc->nspp.cell_px;
    d.edge_spacing_px = es;
    d.boundary_spacing_px = bs;
    if (sc->nspp.set.site_offset)
        d.site_offset_px = sc->nspp.site_offset_px;
    return nspp_planner_init(fp->p, &d, &fp->map);
}

static void fp_free(floor_planner *fp)
{
    free(fp->polys);
    free(fp->p);
}

/* Static-layer components of the planner's grid (4-connected free cells): comp[] gets
 * the component of each cell (-1 blocked); returns the count, sizes in *size (malloc'd). */
static int grid_components(const nspp_grid *g, int32_t *comp, long **size)
{
    const long n = (long)g->w * g->h;
    int32_t *st = malloc(sizeof(int32_t) * (size_t)n);
    long *sz = NULL;
    int nc = 0;
    for (long i = 0; i < n; i++)
        comp[i] = nspp_grid_cell_blocked(g, (int32_t)(i % g->w), (int32_t)(i / g->w)) ? -1 : -2;
    for (long i = 0; st && i < n; i++) {
        if (comp[i] != -2)
            continue;
        long *t = realloc(sz, sizeof(long) * (size_t)(nc + 1));
        if (!t)
            break;
        sz = t;
        sz[nc] = 0;
        int sp = 0;
        st[sp++] = (int32_t)i;
        comp[i] = nc;
        while (sp) {
            const int32_t c = st[--sp];
            sz[nc]++;
            const int cx = c % g->w, cy = c / g->w;
            const int nb[4][2] = {{cx - 1, cy}, {cx + 1, cy}, {cx, cy - 1}, {cx, cy + 1}};
            for (int k = 0; k < 4; k++) {
                if (nb[k][0] < 0 || nb[k][1] < 0 || nb[k][0] >= g->w || nb[k][1] >= g->h)
                    continue;
                const int32_t q = nb[k][1] * g->w + nb[k][0];
                if (comp[q] == -2) {
                    comp[q] = nc;
                    st[sp++] = q;
                }
            }
        }
        nc++;
    }
    free(st);
    *size = sz;
    return nc;
}

static nspp_point cell_centre(const nspp_grid *g, long i)
{
    return (nspp_point){g->world.x0 + (int32_t)(i % g->w) * g->cell_px + g->cell_px / 2,
                        g->world.y0 + (int32_t)(i / g->w) * g->cell_px + g->cell_px / 2};
}

/* tb_rosmap_gvd_check with a budget: when the static sites exceed max_sites, no plan is
 * made and 1 is returned (*sites holds the count). */
static int gvd_check_budget(const tb_scenario *sc, float es, float bs, int max_sites, int *plans, int *failed,
                            int *sites)
{
    floor_planner fp;
    *plans = *failed = *sites = 0;
    nspp_status st = fp_init(&fp, sc, max_radius(sc), es, bs);
    if (st != NSPP_OK) {
        /* Count the sites the floor asks for (for the message). */
        const int big = 1 << 20;
        nspp_point *all = st == NSPP_ERR_CAPACITY ? malloc(sizeof *all * (size_t)big) : NULL;
        /* The sites' distance from the obstacles as the planner places them (planner.h). */
        const float site_d = NSPP_PLANNER_SITE_OFFSET && fp.p->def.site_offset_px > 0.0f ? fp.p->def.site_offset_px
                                                                                        : fp.p->grid_clear_px;
        if (all && nspp_gvd_sites_static(&fp.map, site_d, es, bs, all, big, sites) != NSPP_OK)
            *sites = 0;
        free(all);
        fp_free(&fp);
        return st;
    }
    *sites = fp.p->n_static_sites;
    const int reserve = (sc->n_robots - 1 + sc->n_movers) * fp.p->def.disk_sites + 1;
    if (*sites + reserve > NSPP_MAX_SITES) {
        fp_free(&fp);
        return NSPP_ERR_CAPACITY;
    }
    if (*sites > max_sites) {
        fp_free(&fp);
        return 1;
    }
    const nspp_grid *g = &fp.p->grid;
    const long n = (long)g->w * g->h;
    int32_t *comp = malloc(sizeof(int32_t) * (size_t)n);
    long *size = NULL;
    const int nc = comp ? grid_components(g, comp, &size) : 0;
    long free_cells = 0;
    for (int c = 0; c < nc; c++)
        free_cells += size[c];
    /* About 120 sample points over the free cells, lattice-spaced; the first cell of each
     * component is its hub. */
    int k = 1;
    while (free_cells / ((long)k * k) > 120)
        k++;
    long *hub = malloc(sizeof(long) * (size_t)(nc + 1));
    for (int c = 0; hub && c < nc; c++)
        hub[c] = -1;
    const nspp_view view = {NULL, 0, NULL};
    nspp_path *path = malloc(sizeof *path);
    for (long i = 0; hub && path && i < n; i++) {
        const int c = comp[i];
        if (c < 0)
            continue;
        const nspp_point q = cell_centre(g, i);
        if (!nspp_grid_point_free(g, q))
            continue;
        if (hub[c] < 0) {
            hub[c] = i;
            continue;
        }
        if ((i % g->w) % k || (i / g->w) % k)
            continue;
        (*plans)++;
        if (nspp_planner_plan(fp.p, &view, cell_centre(g, hub[c]), q, path) != NSPP_OK)
            (*failed)++;
    }
    free(path);
    free(hub);
    free(size);
    free(comp);
    fp_free(&fp);
    return 0;
}

int tb_rosmap_gvd_check(const tb_scenario *sc, float es, float bs, int *plans, int *failed, int *sites)
{
    return gvd_check_budget(sc, es, bs, NSPP_MAX_SITES, plans, failed, sites);
}

int tb_rosmap_choose_spacing(tb_scenario *sc, int site_budget, float max_factor, char *err, size_t err_len)
{
    /* The paper's spacings (edge 1, boundary 2 robot diameters) when they fit and connect;
     * denser when the GVD leaves a free area unconnected; sparser when the sites do not fit
     * NSPP_MAX_SITES with room for the disks in a view, or exceed TB_ROS_SITE_BUDGET (a
     * large floor in a build with large capacities: every plan's diagram holds every
     * static site, so the plan time follows their number). */
    const float d = 2.0f * max_radius(sc);
    static const float factors[] = {1.0f, 0.75f, 0.5f, 1.5f, 2.0f, 3.0f, 4.0f, 6.0f, 8.0f, 12.0f, 16.0f};
    const int nf = (int)(sizeof factors / sizeof factors[0]);
    int best = -1, best_failed = 0, best_plans = 0, best_sites = 0, last_sites = 0;
    /* Pass 1, in the list's order, within the budget. Pass 2, when no spacing within it
     * connects (only when the budget is below the capacity: otherwise pass 1 tried them
     * all): the spacings over the budget from the sparsest on, so the first that
     * connects has the fewest sites. */
    int tried[sizeof factors / sizeof factors[0]] = {0};
    const int passes = site_budget < NSPP_MAX_SITES ? 2 : 1;
    for (int pass = 0; pass < passes && (best < 0 || best_failed > 0); pass++) {
        for (int k = 0; k < nf; k++) {
            const int i = pass ? nf - 1 - k : k;
            if (tried[i] || !(factors[i] < max_factor))
                continue;
            int plans, failed, sites;
            const int st = gvd_check_budget(sc, factors[i] * d, 2.0f * factors[i] * d,
                                            pass ? NSPP_MAX_SITES : site_budget, &plans, &failed, &sites);
            last_sites = sites;
            if (st != 0)
                continue; /* over the capacity (both passes) or the budget (pass 1) */
            tried[i] = 1;
            if (best < 0 || failed < best_failed) {
                best = i;
                best_failed = failed;
                best_plans = plans;
                best_sites = sites;
            }
            if (failed == 0)
                break;
        }
    }
    if (best < 0)
        return sfail(err, err_len, sc->file, "$.world.ros_map",
                     "the floor needs more than NSPP_MAX_SITES (%d) Voronoi sites at every extra-corner spacing up to "
                     "%g robot diameters (%d static sites there from %d polygons, plus %d for the disks in a view)",
                     NSPP_MAX_SITES, (double)factors[nf - 1], last_sites, sc->n_obstacles,
                     (sc->n_robots - 1 + sc->n_movers) * 8 + 1);
    sc->nspp.edge_spacing_px = factors[best] * d;
    sc->nspp.boundary_spacing_px = 2.0f * factors[best] * d;
    sc->nspp.set.edge_spacing = sc->nspp.set.boundary_spacing = 1;
    sc->import.spacing_auto = 1;
    sc->import.gvd_plans = best_plans;
    sc->import.gvd_failed = best_failed;
    sc->import.static_sites = best_sites;
    /* A start or goal the static floor cuts off was refused by the loader's
     * reachability check (testbed/reach.h) before the spacing was chosen. */
    return 0;
}

void tb_rosmap_choose_window(tb_scenario *sc)
{
    /* Every full plan builds the diagram of every static site (about 46 ms a plan with
     * 7 122 sites, 150 m, docs/ros-maps.md#limits-measured-today): on a floor with many,
     * a windowed plan with long legs spliced into the static roadmap
     * (docs/scale.md#windowed-plans) unless the scenario sets its own window. */
#if NSPP_MAX_WINDOW_SITES > 0
    if (!sc->import.ros || sc->nspp.set.window || sc->import.static_sites <= TB_ROS_WINDOW_SITES)
        return;
    sc->nspp.window_px = TB_ROS_WINDOW_DIAMETERS * 2.0f * max_radius(sc);
    sc->nspp.set.window = 1;
#else
    (void)sc;
#endif
}

void tb_rosmap_choose_site_offset(tb_scenario *sc)
{
    /* The static sites half of radius + margin out (docs/ros-maps.md#narrow-corridors):
     * a corridor is then planned from one map cell over the grid's bound. */
    if (!sc->import.ros || sc->nspp.set.site_offset)
        return;
    sc->nspp.site_offset_px = 0.5f * (max_radius(sc) + sc->nspp.margin_px);
    sc->nspp.set.site_offset = 1;
}

int tb_rosmap_scenario_finish(tb_scenario *sc, char *err, size_t err_len)
{
    if (!sc->import.ros)
        return 0;
    tb_rosmap_choose_site_offset(sc);
    if (sc->nspp.set.edge_spacing)
        return 0;
    if (tb_rosmap_choose_spacing(sc, TB_ROS_SITE_BUDGET, 1e30f, err, err_len))
        return 2;
    tb_rosmap_choose_window(sc);
    return 0;
}

double tb_rosmap_corridor_px(double radius_px, double margin_px, int cell_px)
{
    return 2.0 * (radius_px + margin_px) + (1.0 + sqrt(2.0)) * cell_px;
}

/* ------------------------------------------------------------------ robot placement */

static uint32_t lcg(uint32_t *s)
{
    *s = *s * 1664525u + 1013904223u;
    return *s >> 8;
}

int tb_rosmap_place_robots(tb_scenario *sc, int n, float radius_px, float speed_px_s, unsigned seed)
{
    if (n < 1 || n > NSPP_MAX_ROBOTS)
        return -1;
    sc->n_robots = n;
    for (int i = 0; i < n; i++)
        sc->robots[i].radius_px = radius_px;
    floor_planner fp;
    const float es = sc->nspp.set.edge_spacing ? sc->nspp.edge_spacing_px : 0.0f;
    const float bs = sc->nspp.set.boundary_spacing ? sc->nspp.boundary_spacing_px : 0.0f;
    if (fp_init(&fp, sc, radius_px, es, bs) != NSPP_OK) {
        fp_free(&fp);
        return -1;
    }
    const nspp_grid *g = &fp.p->grid;
    const long cells = (long)g->w * g->h;
    int32_t *comp = malloc(sizeof(int32_t) * (size_t)cells);
    int32_t *dist = malloc(sizeof(int32_t) * (size_t)cells), *q = malloc(sizeof(int32_t) * (size_t)cells);
    long *size = NULL;
    int rc = -1, nc = 0;
    nspp_point *pts = malloc(sizeof(nspp_point) * (size_t)(2 * n));
    float *best = malloc(sizeof(float) * (size_t)cells);
    nspp_path *path = malloc(sizeof *path);
    if (!comp || !dist || !q || !pts || !best || !path)
        goto out;
    nc = grid_components(g, comp, &size);
    int big = -1;
    for (int c = 0; c < nc; c++)
        if (big < 0 || size[c] > size[big])
            big = c;
    if (big < 0)
        goto out;
    /* Cells' distance (4-steps) to the nearest blocked cell: robots stand a robot radius
     * (and a cell) clear of the dilated walls, so others can pass them. */
    long qh = 0, qt = 0;
    for (long i = 0; i < cells; i++) {
        dist[i] = comp[i] == -1 ? 0 : -1;
        if (!dist[i])
            q[qt++] = (int32_t)i;
    }
    while (qh < qt) {
        const int32_t c = q[qh++];
        const int cx = c % g->w, cy = c / g->w;
        const int nb[4][2] = {{cx - 1, cy}, {cx + 1, cy}, {cx, cy - 1}, {cx, cy + 1}};
        for (int k = 0; k < 4; k++) {
            if (nb[k][0] < 0 || nb[k][1] < 0 || nb[k][0] >= g->w || nb[k][1] >= g->h)
                continue;
            const int32_t t = nb[k][1] * g->w + nb[k][0];
            if (dist[t] < 0) {
                dist[t] = dist[c] + 1;
                q[qt++] = t;
            }
        }
    }
    const int need = (int)ceilf(radius_px / (float)g->cell_px) + 1;
    /* Farthest-point sampling over the roomy cells of the largest area. */
    long first = -1, roomy = 0;
    uint32_t s = seed * 2654435761u + 1u;
    for (long i = 0; i < cells; i++) {
        best[i] = -1.0f;
        if (comp[i] == big && dist[i] > need && nspp_grid_point_free(g, cell_centre(g, i)))
            best[i] = 3.0e38f, roomy++;
    }
    if (roomy < 2L * n)
        goto out;
    long pick = (long)(lcg(&s) % (uint32_t)roomy);
    for (long i = 0; i < cells; i++)
        if (best[i] >= 0.0f && pick-- == 0) {
            first = i;
            break;
        }
    for (int k = 0; k < 2 * n; k++) {
        long arg = first;
        if (k > 0) {
            float bd = -1.0f;
            for (long i = 0; i < cells; i++)
                if (best[i] > bd) {
                    bd = best[i];
                    arg = i;
                }
            if (bd < 2.5f * radius_px + sc->nspp.margin_px)
                goto out; /* too crowded */
        }
        pts[k] = cell_centre(g, arg);
        for (long i = 0; i < cells; i++)
            if (best[i] >= 0.0f) {
                const nspp_point c = cell_centre(g, i);
                const float dd = hypotf((float)(c.x - pts[k].x), (float)(c.y - pts[k].y));
                if (dd < best[i])
                    best[i] = dd;
            }
    }
    /* Starts: the even samples; goals: the odd ones, each robot the farthest unused. */
    int used[2 * NSPP_MAX_ROBOTS] = {0};
    for (int i = 0; i < n; i++) {
        const nspp_point a = pts[2 * i];
        /* The farthest unused goal this robot, alone, has a path to. */
        int gi = -1;
        int tried[NSPP_MAX_ROBOTS] = {0};
        for (;;) {
            int cand = -1;
            float gd = -1.0f;
            for (int j = 0; j < n; j++) {
                if (used[j] || tried[j])
                    continue;
                const nspp_point b = pts[2 * j + 1];
                const float dd = hypotf((float)(a.x - b.x), (float)(a.y - b.y));
                if (dd > gd) {
                    gd = dd;
                    cand = j;
                }
            }
            if (cand < 0)
                break;
            tried[cand] = 1;
            const nspp_view view = {NULL, 0, NULL};
            if (nspp_planner_plan(fp.p, &view, a, pts[2 * cand + 1], path) == NSPP_OK) {
                gi = cand;
                break;
            }
        }
        if (gi < 0) {
            rc = -2;
            goto out;
        }
        used[gi] = 1;
        const nspp_point b = pts[2 * gi + 1];
        tb_robot_spec *r = &sc->robots[i];
        memset(r, 0, sizeof *r);
        r->priority = i + 1;
        r->radius_px = radius_px;
        r->start = nspp_vec_of(a);
        r->goal = nspp_vec_of(b);
        r->heading_deg = (float)(atan2(b.y - a.y, b.x - a.x) * 180.0 / 3.14159265358979323846);
        r->speed_px_s = speed_px_s;
    }
    rc = 0;
out:
    free(comp);
    free(dist);
    free(q);
    free(size);
    free(pts);
    free(best);
    free(path);
    fp_free(&fp);
    return rc;
}

/* ------------------------------------------------------------------ overlay picture */

typedef struct pic {
    int w, h;
    uint8_t *rgb;
} pic;

static void put(pic *p, int x, int y, uint8_t r, uint8_t g, uint8_t b, int alpha)
{
    if (x < 0 || y < 0 || x >= p->w || y >= p->h)
        return;
    uint8_t *q = &p->rgb[3 * ((size_t)y * (size_t)p->w + (size_t)x)];
    q[0] = (uint8_t)((q[0] * (255 - alpha) + r * alpha) / 255);
    q[1] = (uint8_t)((q[1] * (255 - alpha) + g * alpha) / 255);
    q[2] = (uint8_t)((q[2] * (255 - alpha) + b * alpha) / 255);
}

static void line(pic *p, double x0, double y0, double x1, double y1, uint8_t r, uint8_t g, uint8_t b)
{
    const int steps = (int)(fmax(fabs(x1 - x0), fabs(y1 - y0)) + 1.0);
    for (int i = 0; i <= steps; i++) {
        const double t = (double)i / steps;
        put(p, (int)lround(x0 + (x1 - x0) * t), (int)lround(y0 + (y1 - y0) * t), r, g, b, 255);
    }
}

static void disk(pic *p, double cx, double cy, double rad, uint8_t r, uint8_t g, uint8_t b, int ring_only)
{
    for (int y = (int)(cy - rad - 1); y <= (int)(cy + rad + 1); y++)
        for (int x = (int)(cx - rad - 1); x <= (int)(cx + rad + 1); x++) {
            const double d = hypot(x - cx, y - cy);
            if (d <= rad && (!ring_only || d >= rad - 1.5))
                put(p, x, y, r, g, b, 255);
        }
}

int tb_rosmap_write_overlay(const char *png, const tb_rosmap *m, const tb_rosfloor *f, const tb_scenario *sc)
{
    int k = 1; /* picture pixels per map cell */
    while ((k + 1) * (f->crop_w > f->crop_h ? f->crop_w : f->crop_h) <= 1200 && k < 8)
        k++;
    pic p = {f->crop_w * k, f->crop_h * k, NULL};
    p.rgb = malloc((size_t)p.w * (size_t)p.h * 3);
    if (!p.rgb)
        return -1;
    for (int y = 0; y < p.h; y++)
        for (int x = 0; x < p.w; x++) {
            const int cx = x / k, cy = y / k;
            const int c = m->cell[(cy + f->crop_y0) * m->w + cx + f->crop_x0];
            uint8_t v = c == TB_ROS_FREE ? 255 : c == TB_ROS_OCCUPIED ? 0 : 150;
            uint8_t *q = &p.rgb[3 * ((size_t)y * (size_t)p.w + (size_t)x)];
            q[0] = q[1] = q[2] = v;
            if (f->dropped[cy * f->crop_w + cx]) {
                q[0] = 230;
                q[1] = 40;
                q[2] = 40;
            }
        }
    const double sc_px = k / f->cell_px; /* picture px per scenario px */
    /* Polygon fill (even-odd scanline, translucent blue), then outlines. */
    for (int i = 0; i < f->n; i++) {
        const tb_obstacle_spec *o = &f->poly[i];
        double ymin = 1e300, ymax = -1e300;
        for (int j = 0; j < o->n; j++) {
            ymin = fmin(ymin, o->v[j].y * sc_px);
            ymax = fmax(ymax, o->v[j].y * sc_px);
        }
        for (int y = (int)floor(ymin); y <= (int)ceil(ymax); y++) {
            const double yc = y + 0.5;
            double xs[2 * NSPP_MAX_POLY_VERTICES];
            int nx = 0;
            for (int j = 0; j < o->n; j++) {
                const double ax = o->v[j].x * sc_px, ay = o->v[j].y * sc_px;
                const double bx = o->v[(j + 1) % o->n].x * sc_px, by = o->v[(j + 1) % o->n].y * sc_px;
                if ((ay <= yc) != (by <= yc))
                    xs[nx++] = ax + (yc - ay) * (bx - ax) / (by - ay);
            }
            for (int a = 1; a < nx; a++)
                for (int b = a; b > 0 && xs[b - 1] > xs[b]; b--) {
                    const double t = xs[b];
                    xs[b] = xs[b - 1];
                    xs[b - 1] = t;
                }
            for (int a = 0; a + 1 < nx; a += 2)
                for (int x = (int)ceil(xs[a] - 0.5); x <= (int)floor(xs[a + 1] - 0.5); x++)
                    put(&p, x, y, 40, 90, 230, 110);
        }
    }
    for (int i = 0; i < f->n; i++) {
        const tb_obstacle_spec *o = &f->poly[i];
        for (int j = 0; j < o->n; j++) {
            const nspp_point a = o->v[j], b = o->v[(j + 1) % o->n];
            line(&p, a.x * sc_px, a.y * sc_px, b.x * sc_px, b.y * sc_px, 20, 50, 200);
        }
        for (int j = 0; j < o->n; j++)
            disk(&p, o->v[j].x * sc_px, o->v[j].y * sc_px, 1.5, 20, 50, 200, 0);
    }
    for (int i = 0; sc && i < sc->n_robots; i++) {
        const tb_robot_spec *r = &sc->robots[i];
        line(&p, r->start.x * sc_px, r->start.y * sc_px, r->goal.x * sc_px, r->goal.y * sc_px, 120, 200, 120);
        disk(&p, r->start.x * sc_px, r->start.y * sc_px, r->radius_px * sc_px, 0, 160, 0, 0);
        disk(&p, r->goal.x * sc_px, r->goal.y * sc_px, r->radius_px * sc_px, 200, 0, 0, 1);
    }
    FILE *fp = fopen(png, "wb");
    if (!fp) {
        free(p.rgb);
        return -1;
    }
    png_structp ps = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = ps ? png_create_info_struct(ps) : NULL;
    if (!ps || !info || setjmp(png_jmpbuf(ps))) {
        png_destroy_write_struct(&ps, &info);
        fclose(fp);
        free(p.rgb);
        return -1;
    }
    png_init_io(ps, fp);
    png_set_IHDR(ps, info, (png_uint_32)p.w, (png_uint_32)p.h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(ps, info);
    for (int y = 0; y < p.h; y++)
        png_write_row(ps, p.rgb + (size_t)y * (size_t)p.w * 3);
    png_write_end(ps, NULL);
    png_destroy_write_struct(&ps, &info);
    free(p.rgb);
    return fclose(fp) ? -1 : 0;
}

/* ------------------------------------------------------------------ --import-ros */

static cJSON *json_point(double x, double y)
{
    const double xy[2] = {x, y};
    return cJSON_CreateDoubleArray(xy, 2);
}

/* The scenario as a px JSON file (no ros_map: every polygon written out). */
static char *scenario_json(const tb_scenario *sc, const tb_rosmap *m, const tb_rosfloor *f, double ppm)
{
    cJSON *root = cJSON_CreateObject();
    cJSON_AddStringToObject(root, "name", sc->name);
    char note[900];
    snprintf(note, sizeof note,
             "imported by testbed --import-ros from %s: %d x %d cells of %.4g m (cropped to %d x %d from cell %d, %d), "
             "%.6g px per m, map origin [%g, %g]; %d polygons, %d specks dropped (%d cells), %d cells filled, %d cuts",
             m->yaml, m->w, m->h, m->resolution_m, f->crop_w, f->crop_h, f->crop_x0, f->crop_y0, ppm, m->origin[0],
             m->origin[1], f->n, f->specks, f->speck_cells, f->filled, f->cuts);
    cJSON_AddStringToObject(root, "$comment", note);
    cJSON *w = cJSON_AddObjectToObject(root, "world");
    cJSON_AddNumberToObject(w, "width", sc->width_px);
    cJSON_AddNumberToObject(w, "height", sc->height_px);
    cJSON_AddNumberToObject(root, "tick", round(sc->tick_s * 1e6) / 1e6);
    cJSON_AddNumberToObject(root, "steps", sc->steps);
    cJSON *rs = cJSON_AddArrayToObject(root, "robots");
    for (int i = 0; i < sc->n_robots; i++) {
        const tb_robot_spec *r = &sc->robots[i];
        cJSON *o = cJSON_CreateObject();
        cJSON_AddNumberToObject(o, "priority", r->priority);
        cJSON_AddNumberToObject(o, "radius", r->radius_px);
        cJSON_AddItemToObject(o, "start", json_point(r->start.x, r->start.y));
        cJSON_AddItemToObject(o, "goal", json_point(r->goal.x, r->goal.y));
        cJSON_AddNumberToObject(o, "heading", round(r->heading_deg * 100.0) / 100.0);
        cJSON_AddNumberToObject(o, "speed", r->speed_px_s);
        cJSON_AddItemToArray(rs, o);
    }
    cJSON *obs = cJSON_AddArrayToObject(root, "obstacles");
    for (int i = 0; i < sc->n_obstacles; i++) {
        cJSON *o = cJSON_CreateObject(), *poly = cJSON_AddArrayToObject(o, "polygon");
        for (int k = 0; k < sc->obstacles[i].n; k++) {
            const int xy[2] = {sc->obstacles[i].v[k].x, sc->obstacles[i].v[k].y};
            cJSON_AddItemToArray(poly, cJSON_CreateIntArray(xy, 2));
        }
        cJSON_AddItemToArray(obs, o);
    }
    cJSON *ns = cJSON_AddObjectToObject(root, "nspp");
    cJSON_AddNumberToObject(ns, "margin", sc->nspp.margin_px);
    cJSON_AddNumberToObject(ns, "cell", sc->nspp.cell_px);
    cJSON_AddNumberToObject(ns, "edge_spacing", sc->nspp.edge_spacing_px);
    cJSON_AddNumberToObject(ns, "boundary_spacing", sc->nspp.boundary_spacing_px);
    if (sc->nspp.set.site_offset)
        cJSON_AddNumberToObject(ns, "site_offset", sc->nspp.site_offset_px);
    if (sc->nspp.set.window)
        cJSON_AddNumberToObject(ns, "window", sc->nspp.window_px);
    char *text = cJSON_Print(root);
    cJSON_Delete(root);
    return text;
}

static int import_usage(const char *what, const char *got)
{
    if (got)
        fprintf(stderr, "testbed: --import-ros: %s, got \"%s\"\n", what, got);
    else
        fprintf(stderr, "testbed: --import-ros: %s\n", what);
    return 2;
}

static tb_scenario g_imp; /* large; one per process */

int tb_rosmap_import_main(int argc, char **argv)
{
    const char *yaml = NULL, *out = NULL;
    tb_rosmap_opts o = tb_rosmap_opts_default();
    long robots = 8;
    double radius_m = 0.2, speed_m_s = 1.0;
    unsigned seed = 1;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        char *end = NULL;
        if (!strcmp(a, "--import-ros") || !strcmp(a, "-o") || !strcmp(a, "--out") || !strcmp(a, "--px-per-m") ||
            !strcmp(a, "--robots") || !strcmp(a, "--radius") || !strcmp(a, "--speed") ||
            !strcmp(a, "--speck-cells") || !strcmp(a, "--seed")) {
            if (!v)
                return import_usage("option needs an argument", a);
            i++;
            errno = 0;
            if (!strcmp(a, "--import-ros")) {
                yaml = v;
            } else if (!strcmp(a, "-o") || !strcmp(a, "--out")) {
                out = v;
            } else if (!strcmp(a, "--px-per-m")) {
                o.px_per_m = strtod(v, &end);
                if (errno || *end || !(o.px_per_m >= 1.0 && o.px_per_m <= 10000.0))
                    return import_usage("--px-per-m: expected a number in 1 ... 10000", v);
            } else if (!strcmp(a, "--robots")) {
                robots = strtol(v, &end, 10);
                if (errno || *end || robots < 1 || robots > NSPP_MAX_ROBOTS)
                    return import_usage("--robots: expected 1 ... NSPP_MAX_ROBOTS (32)", v);
            } else if (!strcmp(a, "--radius") || !strcmp(a, "--speed")) {
                const double x = strtod(v, &end);
                if (errno || *end || !(x > 0.0) || !isfinite(x))
                    return import_usage(!strcmp(a, "--radius") ? "--radius: expected metres > 0"
                                                               : "--speed: expected m/s > 0", v);
                *(!strcmp(a, "--radius") ? &radius_m : &speed_m_s) = x;
            } else if (!strcmp(a, "--speck-cells")) {
                const long x = strtol(v, &end, 10);
                if (errno || *end || x < 0 || x > 1000000)
                    return import_usage("--speck-cells: expected 0 ... 1000000", v);
                o.speck_cells = (int)x;
            } else {
                const long x = strtol(v, &end, 10);
                if (errno || *end || x < 0)
                    return import_usage("--seed: expected a non-negative integer", v);
                seed = (unsigned)x;
            }
        } else {
            return import_usage("unknown argument (options: -o FILE, --px-per-m N, --robots N, --radius M, "
                                "--speed M/S, --speck-cells N, --seed N)", a);
        }
    }
    if (!yaml || !out)
        return import_usage("usage: testbed --import-ros floor.yaml -o scenario.json [options]", NULL);
    const size_t ol = strlen(out);
    if (ol < 6 || strcmp(out + ol - 5, ".json"))
        return import_usage("-o: expected a file name ending in .json (the picture goes beside it as .png)", out);
    char err[TB_ERR_MAX];
    tb_rosmap m;
    tb_rosfloor f;
    if (tb_rosmap_load(yaml, &m, err, sizeof err)) {
        tb_rosmap_free(&m);
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    if (tb_rosmap_polygons(&m, &o, &f, err, sizeof err)) {
        tb_rosmap_free(&m);
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    int rc = 2;
    tb_scenario *sc = &g_imp;
    char *text = NULL;
    memset(sc, 0, sizeof *sc);
    if (f.n > NSPP_MAX_OBSTACLES) {
        fprintf(stderr, "%s: converts to %d polygons, more than NSPP_MAX_OBSTACLES (%d) (%d x %d cells, %d cuts)\n",
                yaml, f.n, NSPP_MAX_OBSTACLES, f.crop_w, f.crop_h, f.cuts);
        goto out;
    }
    const char *b = strrchr(out, '/');
    snprintf(sc->name, sizeof sc->name, "%.*s", (int)(strlen(b ? b + 1 : out) - 5), b ? b + 1 : out);
    snprintf(sc->file, sizeof sc->file, "%s", yaml);
    sc->width_px = f.width_px;
    sc->height_px = f.height_px;
    sc->tick_s = TB_DEFAULT_TICK_S;
    sc->steps = TB_DEFAULT_STEPS;
    sc->n_obstacles = f.n;
    memcpy(sc->obstacles, f.poly, sizeof(tb_obstacle_spec) * (size_t)f.n);
    sc->nspp.margin_px = TB_DEFAULT_MARGIN_PX;
    sc->nspp.cell_px = fit_cell(f.width_px, f.height_px);
    sc->nspp.sector_h = TB_DEFAULT_SECTOR_H;
    sc->nspp.sector_deg = TB_DEFAULT_SECTOR_DEG;
    sc->import.ros = 1;
    const float rad = (float)(radius_m * o.px_per_m), spd = (float)(speed_m_s * o.px_per_m);
    /* Spacing first (placement needs a planner; the fleet's disks count in the site
     * budget), then robots, then the spacing again with them. */
    sc->n_robots = (int)robots;
    for (int i = 0; i < sc->n_robots; i++)
        sc->robots[i].radius_px = rad;
    if (tb_rosmap_scenario_finish(sc, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        goto out;
    }
    int pr = tb_rosmap_place_robots(sc, (int)robots, rad, spd, seed);
    /* The connectivity check samples about 120 points; a placed robot without a path
     * means it missed a cut: denser extra corners until the placement plans. */
    float max_factor = 1e30f;
    while (pr == -2 && !sc->import.gvd_failed) {
        max_factor = sc->nspp.edge_spacing_px / (2.0f * rad) - 1e-3f;
        sc->nspp.set.edge_spacing = 0;
        if (tb_rosmap_choose_spacing(sc, TB_ROS_SITE_BUDGET, max_factor, err, sizeof err))
            break;
        pr = tb_rosmap_place_robots(sc, (int)robots, rad, spd, seed);
    }
    if (pr == -2) {
        fprintf(stderr, "%s: a robot placed in the largest free area has no path to any free goal there (robot "
                "alone, edge spacing %.0f px, %d static sites; the check plans: %d of %d failed): the planner cannot "
                "use this floor as it is\n", yaml, (double)sc->nspp.edge_spacing_px, sc->import.static_sites,
                sc->import.gvd_failed, sc->import.gvd_plans);
        goto out;
    } else if (pr) {
        fprintf(stderr, "%s: no room for %ld robots of radius %g m in the largest free area\n", yaml, robots, radius_m);
        goto out;
    }
    sc->nspp.set.edge_spacing = 0;
    if (tb_rosmap_choose_spacing(sc, TB_ROS_SITE_BUDGET, max_factor, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        goto out;
    }
    tb_rosmap_choose_window(sc);
    if (tb_scenario_check(sc, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        goto out;
    }
    text = scenario_json(sc, &m, &f, o.px_per_m);
    char png[1024], tmp[1100];
    snprintf(png, sizeof png, "%.*s.png", (int)(ol - 5), out);
    snprintf(tmp, sizeof tmp, "%s.tmp", out);
    FILE *fp = text ? fopen(tmp, "wb") : NULL;
    if (!fp || fputs(text, fp) < 0 || fputc('\n', fp) < 0 || fclose(fp)) {
        fprintf(stderr, "testbed: %s: cannot write: %s\n", out, strerror(errno));
        remove(tmp);
        rc = 3;
        goto out;
    }
    if (tb_rosmap_write_overlay(png, &m, &f, sc) || rename(tmp, out)) {
        fprintf(stderr, "testbed: %s: cannot write: %s\n", png, strerror(errno));
        remove(tmp);
        remove(png);
        rc = 3;
        goto out;
    }
    char win[64] = "";
    if (sc->nspp.set.window)
        snprintf(win, sizeof win, ", window %.0f px", (double)sc->nspp.window_px);
    printf("%s: %d x %d cells of %g m -> %d x %d px world, %d polygons (%d specks of <= %d cells dropped, %d cells "
           "filled, %d cuts), %d robots, edge spacing %.0f px (%d static sites; GVD check %d/%d plans ok), grid %d px "
           "(corridors under %.2f m closed)%s\n",
           yaml, m.w, m.h, m.resolution_m, sc->width_px, sc->height_px, f.n, f.specks, o.speck_cells, f.filled, f.cuts,
           sc->n_robots, (double)sc->nspp.edge_spacing_px, sc->import.static_sites,
           sc->import.gvd_plans - sc->import.gvd_failed, sc->import.gvd_plans, sc->nspp.cell_px,
           tb_rosmap_corridor_px(rad, sc->nspp.margin_px, sc->nspp.cell_px) / o.px_per_m, win);
    if (sc->import.gvd_failed)
        printf("warning: %d of %d check plans (robot alone, same free area) found no path at every spacing tried: "
               "some passage is too narrow for the planner; see docs/ros-maps.md\n",
               sc->import.gvd_failed, sc->import.gvd_plans);
    printf("wrote %s and %s\n", out, png);
    rc = 0;
out:
    free(text);
    tb_rosfloor_free(&f);
    tb_rosmap_free(&m);
    return rc;
}
