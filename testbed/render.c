/* Frames with OSMesa + libpng (see render.h). */
#include "render.h"

#include <GL/osmesa.h>
#include <GL/gl.h>
#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "physics.h"

#define TB_TAU 6.28318530717958647692f

struct tb_renderer {
    OSMesaContext ctx;
    uint8_t *buf;
    int w, h;
    const tb_scenario *sc;
    float dilate;
    int n_pieces;
    tb_convex *pieces;
    int *piece_obstacle; /* which obstacle each piece belongs to */
};

/* ---------------------------------------------------------------- palette */

static const uint8_t PALETTE[][3] = {
    {214, 39, 40},   /* 1 red (the paper's robot-1) */
    {110, 110, 110}, /* 2 grey (robot-2) */
    {230, 170, 0},   /* 3 yellow (robot-3) */
    {31, 119, 180},  /* 4 blue */
    {160, 30, 110},  /* 5 magenta (green is taken by planned paths and the GVD) */
    {148, 103, 189}, /* 6 purple */
    {255, 127, 14},  /* 7 orange */
    {23, 190, 207},  /* 8 teal */
    {140, 86, 75},   /* 9 brown */
    {227, 119, 194}, /* 10 pink */
};

void tb_render_robot_rgb(int number, uint8_t rgb[3])
{
    const int n = (int)(sizeof PALETTE / sizeof PALETTE[0]);
    const int k = ((number - 1) % n + n) % n;
    memcpy(rgb, PALETTE[k], 3);
}

static void color_robot(int number, float a)
{
    uint8_t c[3];
    tb_render_robot_rgb(number, c);
    glColor4f(c[0] / 255.0f, c[1] / 255.0f, c[2] / 255.0f, a);
}

/* ---------------------------------------------------------------- 3x5 font */

/* Each glyph: 5 rows of 3 columns, '#' = on. */
static const char FONT_CHARS[] = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZ.:-=/()";
static const char *const FONT[] = {
    "####.##.##.####", ".#.##..#..#.###", "###..#####..###", "###..####..####", "#.##.####..#..#",
    "####..###..####", "####..####.####", "###..#..#..#..#", "####.#####.####", "####.####..####",
    ".#.#.#####.##.#", "##.#.###.#.###.", "####..#..#..###", "##.#.##.##.###.", "####..##.#..###",
    "####..##.#..#..", "####..#.##.####", "#.##.#####.##.#", "###.#..#..#.###", "..#..#..##.####",
    "#.##.###.#.##.#", "#..#..#..#..###", "#.########.##.#", "##.#.##.##.##.#", "####.##.##.####",
    "####.#####..#..", "####.##.####..#", "##.#.###.#.##.#", "####..###..####", "###.#..#..#..#.",
    "#.##.##.##.####", "#.##.##.##.#.#.", "#.##.########.#", "#.##.#.#.#.##.#", "#.##.#.#..#..#.",
    "###..#.#.#..###", ".............#.", "....#.....#....", "......###......", "...###...###...",
    "..#..#.#.#..#..", ".#.#..#..#...#.", ".#...#..#..#.#.",
};

static int glyph_on(int g, int row, int col)
{
    const char *s = FONT[g];
    const int i = row * 3 + col;
    return i < (int)strlen(s) && s[i] == '#';
}

static void quad(float x0, float y0, float x1, float y1)
{
    glBegin(GL_QUADS);
    glVertex2f(x0, y0);
    glVertex2f(x1, y0);
    glVertex2f(x1, y1);
    glVertex2f(x0, y1);
    glEnd();
}

/* Text with its top-left corner at (x, y), s px per font pixel. Lower case is upper. */
static float text_width(const char *t, float s) { return (float)strlen(t) * 4.0f * s - s; }

static void text(float x, float y, float s, const char *t)
{
    for (; *t; t++, x += 4.0f * s) {
        char ch = *t;
        if (ch >= 'a' && ch <= 'z')
            ch = (char)(ch - 'a' + 'A');
        const char *p = strchr(FONT_CHARS, ch);
        if (ch == ' ' || !p)
            continue;
        const int g = (int)(p - FONT_CHARS);
        for (int row = 0; row < 5; row++)
            for (int col = 0; col < 3; col++)
                if (glyph_on(g, row, col))
                    quad(x + col * s, y + row * s, x + (col + 1) * s, y + (row + 1) * s);
    }
}

/* ---------------------------------------------------------------- shapes */

static void disk(float cx, float cy, float r)
{
    const int n = r > 30.0f ? 64 : 32;
    glBegin(GL_TRIANGLE_FAN);
    glVertex2f(cx, cy);
    for (int i = 0; i <= n; i++) {
        const float t = TB_TAU * (float)i / (float)n;
        glVertex2f(cx + r * cosf(t), cy + r * sinf(t));
    }
    glEnd();
}

static void ring(float cx, float cy, float r)
{
    const int n = 48;
    glBegin(GL_LINE_LOOP);
    for (int i = 0; i < n; i++) {
        const float t = TB_TAU * (float)i / (float)n;
        glVertex2f(cx + r * cosf(t), cy + r * sinf(t));
    }
    glEnd();
}

static void convex_fill(const tb_convex *c)
{
    glBegin(GL_POLYGON);
    for (int i = 0; i < c->n; i++)
        glVertex2f((float)c->v[i].x, (float)c->v[i].y);
    glEnd();
}

/* Minkowski sum of a convex piece and a disk of radius d: the piece, a rectangle on
 * every edge and a disk on every vertex. */
static void convex_dilated(const tb_convex *c, float d)
{
    convex_fill(c);
    for (int i = 0; i < c->n; i++) {
        const nspp_point a = c->v[i], b = c->v[(i + 1) % c->n];
        const float ex = (float)(b.x - a.x), ey = (float)(b.y - a.y);
        const float len = sqrtf(ex * ex + ey * ey);
        if (len <= 0.0f)
            continue;
        const float nx = ey / len * d, ny = -ex / len * d;
        glBegin(GL_QUADS);
        glVertex2f((float)a.x - nx, (float)a.y - ny);
        glVertex2f((float)b.x - nx, (float)b.y - ny);
        glVertex2f((float)b.x + nx, (float)b.y + ny);
        glVertex2f((float)a.x + nx, (float)a.y + ny);
        glEnd();
        disk((float)a.x, (float)a.y, d);
    }
}

static void sector(nspp_vec p, float heading, float r, float half)
{
    const int n = 24;
    glBegin(GL_TRIANGLE_FAN);
    glVertex2f(p.x, p.y);
    for (int i = 0; i <= n; i++) {
        const float t = heading - half + 2.0f * half * (float)i / (float)n;
        glVertex2f(p.x + r * cosf(t), p.y + r * sinf(t));
    }
    glEnd();
}

/* ---------------------------------------------------------------- renderer */

tb_renderer *tb_render_new(const tb_scenario *sc, float dilate_px, char *err, size_t err_len)
{
    tb_renderer *r = calloc(1, sizeof *r);
    if (!r) {
        snprintf(err, err_len, "out of memory");
        return NULL;
    }
    r->w = sc->width_px;
    r->h = sc->height_px;
    r->sc = sc;
    r->dilate = dilate_px;
    r->buf = malloc((size_t)r->w * (size_t)r->h * 4);
    r->ctx = OSMesaCreateContextExt(OSMESA_RGBA, 16, 0, 0, NULL);
    if (!r->buf || !r->ctx || !OSMesaMakeCurrent(r->ctx, r->buf, GL_UNSIGNED_BYTE, r->w, r->h)) {
        snprintf(err, err_len, "OSMesa: cannot create a %d x %d RGBA context", r->w, r->h);
        tb_render_free(r);
        return NULL;
    }
    OSMesaPixelStore(OSMESA_Y_UP, 0);

    /* Convex pieces of every obstacle (GL_POLYGON fills convex shapes only). */
    int cap = 0;
    for (int k = 0; k < sc->n_obstacles; k++)
        cap += sc->obstacles[k].n;
    r->pieces = malloc(sizeof(tb_convex) * (size_t)(cap > 0 ? cap : 1));
    r->piece_obstacle = malloc(sizeof(int) * (size_t)(cap > 0 ? cap : 1));
    if (!r->pieces || !r->piece_obstacle) {
        snprintf(err, err_len, "out of memory");
        tb_render_free(r);
        return NULL;
    }
    for (int k = 0; k < sc->n_obstacles; k++) {
        const int got = tb_decompose(sc->obstacles[k].v, sc->obstacles[k].n, r->pieces + r->n_pieces,
                                     cap - r->n_pieces);
        for (int i = 0; i < got; i++)
            r->piece_obstacle[r->n_pieces + i] = k;
        if (got > 0)
            r->n_pieces += got;
    }
    return r;
}

void tb_render_free(tb_renderer *r)
{
    if (!r)
        return;
    if (r->ctx)
        OSMesaDestroyContext(r->ctx);
    free(r->buf);
    free(r->pieces);
    free(r->piece_obstacle);
    free(r);
}

const uint8_t *tb_render_pixels(const tb_renderer *r, int *w, int *h)
{
    if (w)
        *w = r->w;
    if (h)
        *h = r->h;
    return r->buf;
}

static void polyline_i(const nspp_point *p, int n)
{
    glBegin(GL_LINE_STRIP);
    for (int i = 0; i < n; i++)
        glVertex2f((float)p[i].x, (float)p[i].y);
    glEnd();
}

static void polyline_f(const nspp_vec *p, int n)
{
    glBegin(GL_LINE_STRIP);
    for (int i = 0; i < n; i++)
        glVertex2f(p[i].x, p[i].y);
    glEnd();
}

void tb_render_frame(tb_renderer *r, const tb_frame *f)
{
    OSMesaMakeCurrent(r->ctx, r->buf, GL_UNSIGNED_BYTE, r->w, r->h);
    glViewport(0, 0, r->w, r->h);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    glOrtho(0, r->w, r->h, 0, -1, 1);
    glMatrixMode(GL_MODELVIEW);
    glLoadIdentity();
    glDisable(GL_DEPTH_TEST);
    glEnable(GL_BLEND);
    glBlendFunc(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA);
    glEnable(GL_LINE_SMOOTH);
    glHint(GL_LINE_SMOOTH_HINT, GL_NICEST);

    const tb_scenario *sc = r->sc;
    const float W = (float)r->w, H = (float)r->h, d = r->dilate;

    /* World and its dilated boundary (light band), outside dark. */
    if (sc->circle) {
        const float R = (W < H ? W : H) * 0.5f;
        glClearColor(0.35f, 0.35f, 0.38f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT);
        glColor4f(0.86f, 0.89f, 0.94f, 1.0f);
        disk(W * 0.5f, H * 0.5f, R);
        glColor4f(1.0f, 1.0f, 1.0f, 1.0f);
        disk(W * 0.5f, H * 0.5f, R - d);
    } else {
        glClearColor(0.86f, 0.89f, 0.94f, 1.0f);
        glClear(GL_COLOR_BUFFER_BIT);
        glColor4f(1.0f, 1.0f, 1.0f, 1.0f);
        quad(d, d, W - d, H - d);
    }

    /* Dilated obstacles (margins), then the obstacles. */
    glColor4f(0.86f, 0.89f, 0.94f, 1.0f);
    for (int i = 0; i < r->n_pieces; i++)
        convex_dilated(&r->pieces[i], d);
    if (!f->final_picture) {
        for (int i = 0; i < f->n_view_disks; i++)
            disk(f->view_disks[i].c.x, f->view_disks[i].c.y, f->view_disks[i].r + f->view_dilate_px);
    }
    glColor4f(0.18f, 0.2f, 0.25f, 1.0f);
    for (int i = 0; i < r->n_pieces; i++)
        convex_fill(&r->pieces[i]);

    /* Moving obstacles. */
    for (int k = 0; k < f->n_movers; k++) {
        glColor4f(0.45f, 0.3f, 0.15f, 1.0f);
        disk(f->movers[k].c.x, f->movers[k].c.y, f->movers[k].r);
    }

    if (!f->final_picture) {
        /* Sectors (Eq. 6), translucent. */
        for (int i = 0; i < f->n_robots; i++) {
            const tb_frame_robot *b = &f->robots[i];
            if (b->sector_r_px <= 0.0f || b->arrived)
                continue;
            color_robot(b->number, 0.12f);
            sector(b->pos, b->heading_rad, b->sector_r_px, b->sector_half_rad);
        }
        /* The chosen robot's GVD: links and navigation points. */
        glLineWidth(1.0f);
        glColor4f(0.1f, 0.55f, 0.2f, 0.55f);
        glBegin(GL_LINES);
        for (int e = 0; e < f->n_gvd_edges; e++) {
            glVertex2f(f->gvd_edges[2 * e].x, f->gvd_edges[2 * e].y);
            glVertex2f(f->gvd_edges[2 * e + 1].x, f->gvd_edges[2 * e + 1].y);
        }
        glEnd();
        glColor4f(0.05f, 0.45f, 0.15f, 0.9f);
        for (int k = 0; k < f->n_nav; k++)
            quad(f->nav[k].x - 1.5f, f->nav[k].y - 1.5f, f->nav[k].x + 1.5f, f->nav[k].y + 1.5f);
    }

    /* Trails (trajectories so far). */
    glLineWidth(f->final_picture ? 2.5f : 2.0f);
    for (int i = 0; i < f->n_robots; i++) {
        const tb_frame_robot *b = &f->robots[i];
        if (b->trail && b->trail_n > 1) {
            color_robot(b->number, f->final_picture ? 0.9f : 0.8f);
            polyline_f(b->trail, b->trail_n);
        }
    }
    if (!f->final_picture) {
        /* Planned paths: thin, dark version of the robot's colour, with waypoints. */
        glLineWidth(1.5f);
        for (int i = 0; i < f->n_robots; i++) {
            const tb_frame_robot *b = &f->robots[i];
            if (!b->path || b->path_n < 2 || b->arrived)
                continue;
            glColor4f(0.0f, 0.6f, 0.0f, 0.9f);
            polyline_i(b->path, b->path_n);
            for (int k = 1; k < b->path_n; k++)
                quad((float)b->path[k].x - 2.0f, (float)b->path[k].y - 2.0f, (float)b->path[k].x + 2.0f,
                     (float)b->path[k].y + 2.0f);
        }
    }
    /* Goals: crosses in the robot's colour; starts: squares. */
    glLineWidth(2.0f);
    for (int i = 0; i < f->n_robots; i++) {
        const tb_frame_robot *b = &f->robots[i];
        color_robot(b->number, 1.0f);
        if (b->show_start) {
            glBegin(GL_LINE_LOOP);
            glVertex2f(b->start.x - 6, b->start.y - 6);
            glVertex2f(b->start.x + 6, b->start.y - 6);
            glVertex2f(b->start.x + 6, b->start.y + 6);
            glVertex2f(b->start.x - 6, b->start.y + 6);
            glEnd();
        }
        glBegin(GL_LINES);
        glVertex2f(b->goal.x - 6, b->goal.y - 6);
        glVertex2f(b->goal.x + 6, b->goal.y + 6);
        glVertex2f(b->goal.x - 6, b->goal.y + 6);
        glVertex2f(b->goal.x + 6, b->goal.y - 6);
        glEnd();
    }
    /* Robots: body in their colour, heading tick, number above. */
    for (int i = 0; i < f->n_robots; i++) {
        const tb_frame_robot *b = &f->robots[i];
        color_robot(b->number, 1.0f);
        disk(b->pos.x, b->pos.y, b->radius_px);
        if (b->waiting) {
            glColor4f(1.0f, 1.0f, 1.0f, 1.0f);
            disk(b->pos.x, b->pos.y, b->radius_px * 0.55f);
        }
        glColor4f(0.0f, 0.0f, 0.0f, 1.0f);
        glLineWidth(1.5f);
        ring(b->pos.x, b->pos.y, b->radius_px);
        glBegin(GL_LINES);
        glVertex2f(b->pos.x, b->pos.y);
        glVertex2f(b->pos.x + b->radius_px * cosf(b->heading_rad), b->pos.y + b->radius_px * sinf(b->heading_rad));
        glEnd();
        char num[16];
        snprintf(num, sizeof num, "%d", b->number);
        const float s = 3.0f;
        text(b->pos.x - text_width(num, s) * 0.5f, b->pos.y - b->radius_px - 6.0f * s, s, num);
    }

    /* Collision counter and time (paper Fig. 9a: top-left corner), on a box that
     * fits the text. */
    char line1[64], line2[64];
    snprintf(line1, sizeof line1, "COLLISIONS %d", f->collisions);
    if (f->view_number > 0 && !f->final_picture)
        snprintf(line2, sizeof line2, "T %.1f S  GVD %d", f->time_s, f->view_number);
    else
        snprintf(line2, sizeof line2, "T %.1f S", f->time_s);
    const float tw = fmaxf(text_width(line1, 3), text_width(line2, 3));
    glColor4f(1.0f, 1.0f, 1.0f, 0.85f);
    quad(4, 4, 16 + tw, 4 + 6 * 3 * 2 + 4);
    glColor4f(f->collisions ? 0.8f : 0.0f, 0.0f, 0.0f, 1.0f);
    text(10, 8, 3, line1);
    glColor4f(0.0f, 0.0f, 0.0f, 1.0f);
    text(10, 8 + 6 * 3, 3, line2);
    glFinish();
}

int tb_render_write_png(const tb_renderer *r, const char *path)
{
    FILE *fp = fopen(path, "wb");
    if (!fp)
        return -1;
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png ? png_create_info_struct(png) : NULL;
    uint8_t *row = malloc((size_t)r->w * 3);
    if (!png || !info || !row || setjmp(png_jmpbuf(png))) {
        png_destroy_write_struct(&png, &info);
        free(row);
        fclose(fp);
        return -1;
    }
    png_init_io(png, fp);
    png_set_IHDR(png, info, (png_uint_32)r->w, (png_uint_32)r->h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_set_compression_level(png, 1); /* fast: frames are many */
    png_write_info(png, info);
    for (int y = 0; y < r->h; y++) {
        const uint8_t *src = r->buf + (size_t)y * (size_t)r->w * 4;
        for (int x = 0; x < r->w; x++)
            memcpy(row + 3 * x, src + 4 * x, 3);
        png_write_row(png, row);
    }
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    free(row);
    return fclose(fp) == 0 ? 0 : -1;
}
