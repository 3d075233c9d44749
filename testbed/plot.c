/* Software rasteriser and sweep plots (see plot.h). */
#include "plot.h"

#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

tb_image *tb_image_new(int w, int h, tb_rgb bg)
{
    if (w <= 0 || h <= 0)
        return NULL;
    tb_image *im = malloc(sizeof *im);
    if (!im)
        return NULL;
    im->w = w;
    im->h = h;
    im->rgb = malloc((size_t)w * (size_t)h * 3u);
    if (!im->rgb) {
        free(im);
        return NULL;
    }
    for (size_t i = 0; i < (size_t)w * (size_t)h; i++) {
        im->rgb[3 * i] = bg.r;
        im->rgb[3 * i + 1] = bg.g;
        im->rgb[3 * i + 2] = bg.b;
    }
    return im;
}

void tb_image_free(tb_image *im)
{
    if (im) {
        free(im->rgb);
        free(im);
    }
}

void tb_image_put(tb_image *im, int x, int y, tb_rgb c)
{
    if (x < 0 || y < 0 || x >= im->w || y >= im->h)
        return;
    uint8_t *p = im->rgb + 3 * ((size_t)y * (size_t)im->w + (size_t)x);
    p[0] = c.r;
    p[1] = c.g;
    p[2] = c.b;
}

tb_rgb tb_image_get(const tb_image *im, int x, int y)
{
    tb_rgb c = {0, 0, 0};
    if (x < 0 || y < 0 || x >= im->w || y >= im->h)
        return c;
    const uint8_t *p = im->rgb + 3 * ((size_t)y * (size_t)im->w + (size_t)x);
    c.r = p[0];
    c.g = p[1];
    c.b = p[2];
    return c;
}

void tb_draw_rect(tb_image *im, int x0, int y0, int x1, int y1, tb_rgb c)
{
    if (x0 > x1) {
        int t = x0;
        x0 = x1;
        x1 = t;
    }
    if (y0 > y1) {
        int t = y0;
        y0 = y1;
        y1 = t;
    }
    for (int y = y0 < 0 ? 0 : y0; y < y1 && y < im->h; y++)
        for (int x = x0 < 0 ? 0 : x0; x < x1 && x < im->w; x++)
            tb_image_put(im, x, y, c);
}

void tb_draw_line(tb_image *im, int x0, int y0, int x1, int y1, tb_rgb c)
{
    int dx = abs(x1 - x0), sx = x0 < x1 ? 1 : -1;
    int dy = -abs(y1 - y0), sy = y0 < y1 ? 1 : -1;
    int err = dx + dy;
    for (;;) {
        tb_image_put(im, x0, y0, c);
        if (x0 == x1 && y0 == y1)
            break;
        int e2 = 2 * err;
        if (e2 >= dy) {
            err += dy;
            x0 += sx;
        }
        if (e2 <= dx) {
            err += dx;
            y0 += sy;
        }
    }
}

/* 5x7 glyphs, one byte per row, bit 4 = leftmost column. */
typedef struct glyph {
    char ch;
    uint8_t row[7];
} glyph;

static const glyph k_font[] = {
    {'0', {0x0E, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0E}},
    {'1', {0x04, 0x0C, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'2', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1F}},
    {'3', {0x1F, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0E}},
    {'4', {0x02, 0x06, 0x0A, 0x12, 0x1F, 0x02, 0x02}},
    {'5', {0x1F, 0x10, 0x1E, 0x01, 0x01, 0x11, 0x0E}},
    {'6', {0x06, 0x08, 0x10, 0x1E, 0x11, 0x11, 0x0E}},
    {'7', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}},
    {'8', {0x0E, 0x11, 0x11, 0x0E, 0x11, 0x11, 0x0E}},
    {'9', {0x0E, 0x11, 0x11, 0x0F, 0x01, 0x02, 0x0C}},
    {'A', {0x0E, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'B', {0x1E, 0x11, 0x11, 0x1E, 0x11, 0x11, 0x1E}},
    {'C', {0x0E, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0E}},
    {'D', {0x1C, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1C}},
    {'E', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x1F}},
    {'F', {0x1F, 0x10, 0x10, 0x1E, 0x10, 0x10, 0x10}},
    {'G', {0x0E, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0F}},
    {'H', {0x11, 0x11, 0x11, 0x1F, 0x11, 0x11, 0x11}},
    {'I', {0x0E, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0E}},
    {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0C}},
    {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}},
    {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1F}},
    {'M', {0x11, 0x1B, 0x15, 0x15, 0x11, 0x11, 0x11}},
    {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
    {'O', {0x0E, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
    {'P', {0x1E, 0x11, 0x11, 0x1E, 0x10, 0x10, 0x10}},
    {'Q', {0x0E, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0D}},
    {'R', {0x1E, 0x11, 0x11, 0x1E, 0x14, 0x12, 0x11}},
    {'S', {0x0F, 0x10, 0x10, 0x0E, 0x01, 0x01, 0x1E}},
    {'T', {0x1F, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
    {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0E}},
    {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0A, 0x04}},
    {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0A}},
    {'X', {0x11, 0x11, 0x0A, 0x04, 0x0A, 0x11, 0x11}},
    {'Y', {0x11, 0x11, 0x11, 0x0A, 0x04, 0x04, 0x04}},
    {'Z', {0x1F, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1F}},
    {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}},
    {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
    {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0C, 0x0C}},
    {',', {0x00, 0x00, 0x00, 0x00, 0x0C, 0x04, 0x08}},
    {'-', {0x00, 0x00, 0x00, 0x1F, 0x00, 0x00, 0x00}},
    {'+', {0x00, 0x04, 0x04, 0x1F, 0x04, 0x04, 0x00}},
    {'_', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1F}},
    {'/', {0x00, 0x01, 0x02, 0x04, 0x08, 0x10, 0x00}},
    {':', {0x00, 0x0C, 0x0C, 0x00, 0x0C, 0x0C, 0x00}},
    {'=', {0x00, 0x00, 0x1F, 0x00, 0x1F, 0x00, 0x00}},
    {'%', {0x18, 0x19, 0x02, 0x04, 0x08, 0x13, 0x03}},
    {'#', {0x0A, 0x0A, 0x1F, 0x0A, 0x1F, 0x0A, 0x0A}},
    {'<', {0x02, 0x04, 0x08, 0x10, 0x08, 0x04, 0x02}},
    {'>', {0x08, 0x04, 0x02, 0x01, 0x02, 0x04, 0x08}},
    {'&', {0x0C, 0x12, 0x14, 0x08, 0x15, 0x12, 0x0D}},
    {'\'', {0x04, 0x04, 0x08, 0x00, 0x00, 0x00, 0x00}},
    {'?', {0x0E, 0x11, 0x01, 0x02, 0x04, 0x00, 0x04}},
};

static const uint8_t *glyph_rows(char ch)
{
    if (ch >= 'a' && ch <= 'z')
        ch = (char)(ch - 'a' + 'A');
    for (size_t i = 0; i < sizeof k_font / sizeof k_font[0]; i++)
        if (k_font[i].ch == ch)
            return k_font[i].row;
    return NULL; /* space and unknown characters: blank */
}

int tb_text_width(const char *s, int scale)
{
    int n = (int)strlen(s);
    return n > 0 ? (6 * n - 1) * scale : 0;
}

static int draw_text(tb_image *im, int x, int y, const char *s, int scale, tb_rgb c, int up)
{
    int pen = 0, width = tb_text_width(s, scale);
    for (; *s; s++, pen += 6 * scale) {
        const uint8_t *rows = glyph_rows(*s);
        if (!rows)
            continue;
        for (int r = 0; r < 7; r++)
            for (int col = 0; col < 5; col++) {
                if (!(rows[r] & (0x10 >> col)))
                    continue;
                int gx = pen + col * scale, gy = r * scale;
                if (!up)
                    tb_draw_rect(im, x + gx, y + gy, x + gx + scale, y + gy + scale, c);
                else /* rotated: x grows upwards from (x, y) */
                    tb_draw_rect(im, x + gy, y - gx - scale, x + gy + scale, y - gx, c);
            }
    }
    return width;
}

int tb_draw_text(tb_image *im, int x, int y, const char *s, int scale, tb_rgb c)
{
    return draw_text(im, x, y, s, scale, c, 0);
}

int tb_draw_text_up(tb_image *im, int x, int y, const char *s, int scale, tb_rgb c)
{
    return draw_text(im, x, y, s, scale, c, 1);
}

int tb_image_write_png(const tb_image *im, const char *path)
{
    FILE *f = fopen(path, "wb");
    if (!f)
        return -1;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!png || !info || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        fclose(f);
        return -1;
    }
    png_init_io(png, f);
    png_set_IHDR(png, info, (png_uint_32)im->w, (png_uint_32)im->h, 8, PNG_COLOR_TYPE_RGB,
                 PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < im->h; y++)
        png_write_row(png, im->rgb + 3 * (size_t)y * (size_t)im->w);
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    return fclose(f) == 0 ? 0 : -1;
}

tb_rgb tb_plot_color(int i)
{
    static const tb_rgb k[] = {{31, 119, 180}, {255, 127, 14}, {44, 160, 44}, {214, 39, 40},
                               {148, 103, 189}, {140, 86, 75}};
    return k[(unsigned)i % (sizeof k / sizeof k[0])];
}

static const tb_rgb k_white = {255, 255, 255};
static const tb_rgb k_black = {0, 0, 0};
static const tb_rgb k_grid = {225, 225, 225};

static tb_rgb lighter(tb_rgb c)
{
    tb_rgb o = {(uint8_t)((c.r + 255) / 2), (uint8_t)((c.g + 255) / 2), (uint8_t)((c.b + 255) / 2)};
    return o;
}

/* A "nice" axis step for a range 0..hi with about `ticks` ticks. */
static float nice_step(float hi, int ticks)
{
    if (hi <= 0.0f)
        return 1.0f;
    float raw = hi / (float)ticks;
    float p = powf(10.0f, floorf(log10f(raw)));
    float m = raw / p;
    float s = m < 1.5f ? 1.0f : m < 3.0f ? 2.0f : m < 7.0f ? 5.0f : 10.0f;
    return s * p;
}

static void fmt_num(char *buf, size_t n, float v)
{
    if (fabsf(v) >= 100.0f || v == floorf(v))
        snprintf(buf, n, "%.0f", (double)v);
    else
        snprintf(buf, n, "%.1f", (double)v);
}

/* One bars panel in the box [x0, x1) x [y0, y1). */
static void bars_panel(tb_image *im, int x0, int y0, int x1, int y1, const char *label,
                       const char *const *group_names, int ng, int ns, const float *v, float lo)
{
    float hi = 0.0f;
    for (int i = 0; i < ng * ns; i++)
        if (v[i] > hi)
            hi = v[i];
    if (lo >= hi)
        lo = 0.0f;
    float step = nice_step(hi - lo, 5);
    lo = floorf(lo / step) * step;
    float top = ceilf(hi / step) * step;
    if (top <= lo)
        top = lo + step;
    int ax = x0 + 60, ay = y1 - 50; /* axis origin */
    int w = x1 - ax - 10, h = ay - y0 - 20;
    char buf[32];
    for (float t = lo; t <= top + 0.5f * step; t += step) {
        int y = ay - (int)((t - lo) / (top - lo) * (float)h);
        tb_draw_line(im, ax, y, ax + w, y, k_grid);
        fmt_num(buf, sizeof buf, t);
        tb_draw_text(im, ax - 6 - tb_text_width(buf, 1), y - 3, buf, 1, k_black);
    }
    tb_draw_text_up(im, x0 + 4, ay - h / 2 + tb_text_width(label, 2) / 2, label, 2, k_black);
    int gw = w / (ng > 0 ? ng : 1);
    int bw = (gw - 8) / (ns > 0 ? ns : 1);
    if (bw < 1)
        bw = 1;
    for (int g = 0; g < ng; g++) {
        int gx = ax + g * gw + 4;
        for (int s = 0; s < ns; s++) {
            float val = v[s * ng + g];
            if (val < 0.0f)
                continue;
            int bh = (int)((val - lo) / (top - lo) * (float)h);
            if (bh < 1)
                bh = 1;
            tb_draw_rect(im, gx + s * bw, ay - bh, gx + (s + 1) * bw - 1, ay, tb_plot_color(s));
        }
        const char *name = group_names[g];
        int tw = tb_text_width(name, 1);
        if (tw <= gw - 2)
            tb_draw_text(im, gx + (gw - 8 - tw) / 2, ay + 6, name, 1, k_black);
        else
            tb_draw_text_up(im, gx + (gw - 8) / 2 - 3, ay + 6 + tw, name, 1, k_black);
    }
    tb_draw_line(im, ax, ay, ax + w, ay, k_black);
    tb_draw_line(im, ax, ay, ax, ay - h, k_black);
}

static void legend(tb_image *im, int x, int y, const char *const *names, int ns)
{
    for (int s = 0; s < ns; s++) {
        tb_draw_rect(im, x, y, x + 14, y + 14, tb_plot_color(s));
        x += 20;
        x += tb_draw_text(im, x, y + 0, names[s], 2, k_black) + 24;
    }
}

int tb_plot_bars(const char *path, const char *title, const char *label_a, const char *label_b,
                 const char *const *group_names, int n_groups, const char *const *series_names,
                 int n_series, const float *a, const float *b)
{
    int gw = 16 + 14 * n_series;
    int maxname = 0;
    for (int g = 0; g < n_groups; g++) {
        int tw = tb_text_width(group_names[g], 1);
        maxname = tw > maxname ? tw : maxname;
    }
    int W = 80 + n_groups * gw;
    if (W < 700)
        W = 700;
    int panel = 300 + (maxname > gw ? maxname : 0);
    int H = 70 + 2 * panel;
    tb_image *im = tb_image_new(W, H, k_white);
    if (!im)
        return -1;
    tb_draw_text(im, 10, 8, title, 2, k_black);
    legend(im, 10, 34, series_names, n_series);
    /* Bars start from a floor a little under the smallest value, as in Fig. 16. */
    float mn = 1e30f;
    for (int i = 0; i < n_groups * n_series; i++) {
        if (a[i] >= 0.0f && a[i] < mn)
            mn = a[i];
        if (b[i] >= 0.0f && b[i] < mn)
            mn = b[i];
    }
    float lo = mn < 1e29f ? 0.8f * mn : 0.0f;
    bars_panel(im, 0, 60, W, 60 + panel, label_a, group_names, n_groups, n_series, a, lo);
    bars_panel(im, 0, 60 + panel, W, 60 + 2 * panel, label_b, group_names, n_groups, n_series, b, lo);
    int rc = tb_image_write_png(im, path);
    tb_image_free(im);
    return rc;
}

int tb_plot_hist(const char *path, const char *title, const char *x_label,
                 const char *const *series_names, int n_series, const float *const *values,
                 const int *counts, int bins)
{
    if (bins <= 0 || n_series <= 0)
        return -1;
    float lo = 1e30f, hi = -1e30f;
    for (int s = 0; s < n_series; s++)
        for (int i = 0; i < counts[s]; i++) {
            float v = values[s][i];
            if (!isfinite(v))
                continue;
            lo = v < lo ? v : lo;
            hi = v > hi ? v : hi;
        }
    if (lo > hi) {
        lo = 0.0f;
        hi = 1.0f;
    }
    float step = nice_step(hi - lo > 1.0f ? hi - lo : 1.0f, 8);
    lo = floorf(lo / step) * step;
    hi = (floorf(hi / step) + 1.0f) * step;
    int W = 900, ph = 150, H = 60 + n_series * ph + 50;
    tb_image *im = tb_image_new(W, H, k_white);
    if (!im)
        return -1;
    int *hist = calloc((size_t)bins, sizeof *hist);
    if (!hist) {
        tb_image_free(im);
        return -1;
    }
    tb_draw_text(im, 10, 8, title, 2, k_black);
    int ax = 70, aw = W - ax - 20;
    char buf[48];
    for (int s = 0; s < n_series; s++) {
        memset(hist, 0, (size_t)bins * sizeof *hist);
        int peak = 1;
        for (int i = 0; i < counts[s]; i++) {
            float v = values[s][i];
            if (!isfinite(v))
                continue;
            int k = (int)((v - lo) / (hi - lo) * (float)bins);
            k = k < 0 ? 0 : (k >= bins ? bins - 1 : k);
            if (++hist[k] > peak)
                peak = hist[k];
        }
        int y1 = 60 + (s + 1) * ph - 10, y0 = 60 + s * ph + 20;
        tb_draw_line(im, ax, y1, ax + aw, y1, k_black);
        tb_draw_line(im, ax, y0, ax, y1, k_black);
        snprintf(buf, sizeof buf, "%s  N=%d", series_names[s], counts[s]);
        tb_draw_text(im, ax + 6, y0 - 16, buf, 2, tb_plot_color(s));
        snprintf(buf, sizeof buf, "%d", peak);
        tb_draw_text(im, ax - 6 - tb_text_width(buf, 1), y0, buf, 1, k_black);
        tb_draw_text(im, ax - 12, y1 - 7, "0", 1, k_black);
        for (int k = 0; k < bins; k++) {
            if (!hist[k])
                continue;
            int bx0 = ax + 1 + (int)((float)k * (float)aw / (float)bins);
            int bx1 = ax + (int)((float)(k + 1) * (float)aw / (float)bins);
            int bh = (int)((float)hist[k] / (float)peak * (float)(y1 - y0));
            if (bh < 1)
                bh = 1;
            tb_draw_rect(im, bx0, y1 - bh, bx1 > bx0 ? bx1 : bx0 + 1, y1, tb_plot_color(s));
            tb_draw_rect(im, bx0, y1 - bh, bx1 > bx0 ? bx1 : bx0 + 1, y1 - bh + 1,
                         lighter(k_black));
        }
    }
    int yb = 60 + n_series * ph;
    for (float t = lo; t <= hi + 0.5f * step; t += step) {
        int x = ax + (int)((t - lo) / (hi - lo) * (float)aw);
        tb_draw_line(im, x, yb - 10, x, yb - 5, k_black);
        fmt_num(buf, sizeof buf, t);
        tb_draw_text(im, x - tb_text_width(buf, 1) / 2, yb - 2, buf, 1, k_black);
    }
    tb_draw_text(im, ax + aw / 2 - tb_text_width(x_label, 2) / 2, yb + 16, x_label, 2, k_black);
    free(hist);
    int rc = tb_image_write_png(im, path);
    tb_image_free(im);
    return rc;
}
