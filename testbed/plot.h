/* Small software rasteriser and the sweep plots (libpng output, no OpenGL):
 * an RGB image, lines, filled rectangles, a 5x7 bitmap font (digits, A-Z, a few
 * signs; lower case is drawn as upper case), and two charts:
 *   tb_plot_bars  ATL and MTL bars per method and configuration (paper Fig. 16)
 *   tb_plot_hist  histogram of one value (ATL) per method, one panel per method. */
#ifndef TB_PLOT_H
#define TB_PLOT_H

#include <stdint.h>

typedef struct tb_image {
    int w, h;
    uint8_t *rgb; /* w * h * 3 bytes, row 0 at the top */
} tb_image;

typedef struct tb_rgb {
    uint8_t r, g, b;
} tb_rgb;

/* New image filled with bg; NULL on allocation failure. */
tb_image *tb_image_new(int w, int h, tb_rgb bg);
void tb_image_free(tb_image *im);
/* Pixel access; out-of-range writes are ignored, reads return black. */
void tb_image_put(tb_image *im, int x, int y, tb_rgb c);
tb_rgb tb_image_get(const tb_image *im, int x, int y);
/* Filled rectangle [x0, x1) x [y0, y1) (any corner order), clipped. */
void tb_draw_rect(tb_image *im, int x0, int y0, int x1, int y1, tb_rgb c);
/* Line from (x0, y0) to (x1, y1) inclusive (Bresenham), width 1. */
void tb_draw_line(tb_image *im, int x0, int y0, int x1, int y1, tb_rgb c);
/* Text with the 5x7 font, top-left at (x, y), each font pixel scale x scale.
 * Returns the width drawn, px. Glyph advance is 6 * scale. */
int tb_draw_text(tb_image *im, int x, int y, const char *s, int scale, tb_rgb c);
/* Same, rotated 90 degrees counter-clockwise (reads bottom to top), for axis labels. */
int tb_draw_text_up(tb_image *im, int x, int y, const char *s, int scale, tb_rgb c);
/* Width of a string, px. */
int tb_text_width(const char *s, int scale);
/* Write an RGB PNG. Returns 0 or -1. */
int tb_image_write_png(const tb_image *im, const char *path);

/* Colour of series i (methods: nspp blue, sda orange, roa green, orca red, ...). */
tb_rgb tb_plot_color(int i);

/* Grouped bars, two panels (top: values a, bottom: values b, e.g. ATL and MTL):
 * n_groups groups (configurations) labelled group_names, n_series bars per group
 * (methods) labelled series_names; a[s * n_groups + g]. Values < 0 are drawn as
 * missing. Returns 0 or -1. */
int tb_plot_bars(const char *path, const char *title, const char *label_a, const char *label_b,
                 const char *const *group_names, int n_groups, const char *const *series_names,
                 int n_series, const float *a, const float *b);

/* One histogram panel per series over a shared x range: values[s] has counts[s] values.
 * bins > 0. Returns 0 or -1. */
int tb_plot_hist(const char *path, const char *title, const char *x_label,
                 const char *const *series_names, int n_series, const float *const *values,
                 const int *counts, int bins);

#endif
