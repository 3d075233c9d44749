/* ROS map_server maps as floors (testbed/rosmap.c): YAML, PGM and PNG parsing with every
 * bad field; map_server's pixel rules; the conversion's guarantees on synthetic maps
 * made here (rooms and doors, rack rows, a courtyard, speckle noise; 0.03 / 0.05 / 0.1 m
 * cells): polygons rasterised back cover every occupied cell, free cells farther than
 * the tolerance stay free, wide corridors stay open; a golden scenario; the import CLI;
 * Box2D runs of imported floors with 0 contacts and every robot arriving. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>
#include <png.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <nspp/config.h>
#include <nspp/geom.h>
#include <nspp/planner.h>

#include "cli.h"
#include "rosmap.h"
#include "run.h"
#include "tb_files.h"

#ifndef TB_SRCDIR
#define TB_SRCDIR "."
#endif

const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) { return "leak:libOSMesa.so\nleak:libLLVM\nleak:libgallium\n"; }


static int setup(void **state)
{
    (void)state;
    return tmpdir_make("rosmap");
}

static int teardown(void **state)
{
    (void)state;
    return tmpdir_remove();
}

static void tpath(char *out, size_t n, const char *name)
{
    snprintf(out, n, "%s/%s", tmpdir, name);
}

static void write_text(const char *name, const char *text)
{
    char p[512];
    tpath(p, sizeof p, name);
    FILE *f = fopen(p, "wb");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

static void write_bytes(const char *name, const void *d, size_t n)
{
    char p[512];
    tpath(p, sizeof p, name);
    FILE *f = fopen(p, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(d, 1, n, f), n);
    assert_int_equal(fclose(f), 0);
}

/* ------------------------------------------------------------------ synthetic maps */

typedef struct canvas {
    int w, h;
    double res;
    uint8_t *px; /* gray, map_server convention: 254 free, 0 occupied, 205 unknown */
} canvas;

static canvas canvas_new(double wm, double hm, double res, uint8_t fill)
{
    canvas c = {(int)lround(wm / res), (int)lround(hm / res), res, NULL};
    c.px = malloc((size_t)c.w * (size_t)c.h);
    assert_non_null(c.px);
    memset(c.px, fill, (size_t)c.w * (size_t)c.h);
    return c;
}

/* Rectangle in metres from the image's top-left corner. */
static void rect(canvas *c, double x0, double y0, double x1, double y1, uint8_t v)
{
    for (int y = (int)lround(y0 / c->res); y < (int)lround(y1 / c->res); y++)
        for (int x = (int)lround(x0 / c->res); x < (int)lround(x1 / c->res); x++)
            if (x >= 0 && y >= 0 && x < c->w && y < c->h)
                c->px[y * c->w + x] = v;
}

static void save_map(const canvas *c, const char *stem)
{
    char name[128], hdr[64], yaml[512];
    const int k = snprintf(hdr, sizeof hdr, "P5\n# synthetic\n%d %d\n255\n", c->w, c->h);
    uint8_t *buf = malloc((size_t)k + (size_t)c->w * (size_t)c->h);
    assert_non_null(buf);
    memcpy(buf, hdr, (size_t)k);
    memcpy(buf + k, c->px, (size_t)c->w * (size_t)c->h);
    snprintf(name, sizeof name, "%s.pgm", stem);
    write_bytes(name, buf, (size_t)k + (size_t)c->w * (size_t)c->h);
    free(buf);
    snprintf(yaml, sizeof yaml,
             "image: %s.pgm\nresolution: %g\norigin: [-3.5, 1.25, 0.0]\nnegate: 0\noccupied_thresh: 0.65\n"
             "free_thresh: 0.196\n",
             stem, c->res);
    snprintf(name, sizeof name, "%s.yaml", stem);
    write_text(name, yaml);
}

/* Outer wall (0.1 m) around a floor, unknown outside. */
static canvas floor_box(double wm, double hm, double res)
{
    canvas c = canvas_new(wm, hm, res, 205);
    rect(&c, 0.3, 0.3, wm - 0.3, hm - 0.3, 0);
    rect(&c, 0.4, 0.4, wm - 0.4, hm - 0.4, 254);
    return c;
}

/* Four rooms: a cross of walls with two 1.4 m doors in each arm. */
static canvas map_rooms(double wm, double hm, double res)
{
    canvas c = floor_box(wm, hm, res);
    const double t = res > 0.05 ? 0.1 : 0.06;
    rect(&c, wm / 2 - t, 0.4, wm / 2 + t, hm - 0.4, 0);
    rect(&c, 0.4, hm / 2 - t, wm - 0.4, hm / 2 + t, 0);
    for (int k = 1; k <= 3; k += 2) {
        rect(&c, k * wm / 4 - 0.7, hm / 2 - 0.2, k * wm / 4 + 0.7, hm / 2 + 0.2, 254);
        rect(&c, wm / 2 - 0.2, k * hm / 4 - 0.7, wm / 2 + 0.2, k * hm / 4 + 0.7, 254);
    }
    return c;
}

/* Rack rows: `rows` racks 0.8 m deep with 2 m aisles, open ends. */
static canvas map_racks(double wm, double hm, double res, int rows)
{
    canvas c = floor_box(wm, hm, res);
    for (int i = 0; i < rows; i++) {
        const double y = 2.0 + i * 2.8;
        if (y + 0.8 > hm - 2.0)
            break;
        rect(&c, 2.5, y, wm - 2.5, y + 0.8, 0);
    }
    return c;
}

/* A courtyard: a thick square block with a free yard inside (a hole), and a room
 * inside walls with one door. */
static canvas map_courtyard(double wm, double hm, double res)
{
    canvas c = floor_box(wm, hm, res);
    rect(&c, 1.5, 1.5, 4.0, 4.0, 0);
    rect(&c, 2.0, 2.0, 3.5, 3.5, 254); /* the yard: closed, unreachable */
    rect(&c, wm - 4.5, hm - 4.5, wm - 1.5, hm - 1.5, 0);
    rect(&c, wm - 4.4, hm - 4.4, wm - 1.6, hm - 1.6, 254); /* a room ... */
    rect(&c, wm - 3.6, hm - 4.6, wm - 2.4, hm - 4.3, 254); /* ... with a door */
    rect(&c, wm - 3.5, 1.0, wm - 1.0, 3.0, 0);
    rect(&c, wm - 3.4, 1.1, wm - 1.1, 2.9, 254); /* a closed store room: a hole */
    return c;
}

/* Speckle noise: isolated occupied and unknown cells in the free floor, a few pairs. */
static void speckle(canvas *c, int n, unsigned seed)
{
    for (int i = 0; i < n; i++) {
        seed = seed * 1103515245u + 12345u;
        const int x = (int)((seed >> 8) % (unsigned)c->w);
        seed = seed * 1103515245u + 12345u;
        const int y = (int)((seed >> 8) % (unsigned)c->h);
        if (c->px[y * c->w + x] == 254) {
            c->px[y * c->w + x] = i % 3 ? 0 : 205;
            if (i % 5 == 0 && x + 1 < c->w && c->px[y * c->w + x + 1] == 254)
                c->px[y * c->w + x + 1] = 0;
        }
    }
}

/* ------------------------------------------------------------------ conversion checks */

static int covered(const tb_rosfloor *f, double x, double y)
{
    const nspp_vec p = {(float)x, (float)y};
    for (int i = 0; i < f->n; i++)
        if (nspp_geom_point_in_polygon_f(f->poly[i].v, f->poly[i].n, p) > 0)
            return 1;
    return 0;
}

/* Every occupied cell (after speck drops and fills) is covered (centre and four points
 * a quarter cell in from its corners); every free cell with no occupied cell within one
 * cell (its 3 x 3 block) has an uncovered centre; every polygon is a valid obstacle. */
static void check_conversion(const tb_rosmap *m, const tb_rosfloor *f)
{
    const double s = f->cell_px;
    int occ = 0, far_free = 0;
    for (int i = 0; i < f->n; i++) {
        assert_true(f->poly[i].n >= 3 && f->poly[i].n <= NSPP_MAX_POLY_VERTICES);
        assert_int_equal(nspp_geom_polygon_validate(f->poly[i].v, f->poly[i].n), NSPP_OK);
    }
    for (int y = 0; y < f->crop_h; y++)
        for (int x = 0; x < f->crop_w; x++) {
            const int o = f->occ[y * f->crop_w + x];
            const int orig = m->cell[(y + f->crop_y0) * m->w + x + f->crop_x0] != TB_ROS_FREE;
            if (orig && !o)
                assert_true(f->dropped[y * f->crop_w + x]); /* only specks leave */
            if (o) {
                occ++;
                const double q[5][2] = {{0.5, 0.5}, {0.25, 0.25}, {0.75, 0.25}, {0.25, 0.75}, {0.75, 0.75}};
                for (int k = 0; k < 5; k++)
                    if (!covered(f, (x + q[k][0]) * s, (y + q[k][1]) * s)) {
                        print_error("occupied cell (%d, %d) not covered\n", x + f->crop_x0, y + f->crop_y0);
                        fail();
                    }
                continue;
            }
            int near = 0;
            for (int dy = -1; dy <= 1 && !near; dy++)
                for (int dx = -1; dx <= 1 && !near; dx++) {
                    const int nx = x + dx, ny = y + dy;
                    near = nx >= 0 && ny >= 0 && nx < f->crop_w && ny < f->crop_h && f->occ[ny * f->crop_w + nx];
                }
            if (near)
                continue;
            far_free++;
            if (covered(f, (x + 0.5) * s, (y + 0.5) * s)) {
                print_error("free cell (%d, %d), > 1 cell from any occupied cell, is covered\n", x + f->crop_x0,
                            y + f->crop_y0);
                fail();
            }
        }
    assert_true(occ > 0);
    assert_true(far_free > 0);
}

static void convert(const char *stem, tb_rosmap *m, tb_rosfloor *f, int speck_cells)
{
    char yaml[512], err[TB_ERR_MAX] = "";
    snprintf(yaml, sizeof yaml, "%s/%s.yaml", tmpdir, stem);
    const int rc = tb_rosmap_load(yaml, m, err, sizeof err);
    if (rc)
        print_error("%s\n", err);
    assert_int_equal(rc, 0);
    tb_rosmap_opts o = tb_rosmap_opts_default();
    o.speck_cells = speck_cells;
    const int r2 = tb_rosmap_polygons(m, &o, f, err, sizeof err);
    if (r2)
        print_error("%s\n", err);
    assert_int_equal(r2, 0);
}

static void test_tb_rosmap_rooms_and_doors_conservative(void **state)
{
    (void)state;
    static const double res[3] = {0.03, 0.05, 0.1};
    for (int i = 0; i < 3; i++) {
        canvas c = map_rooms(9.0, 7.0, res[i]);
        save_map(&c, "rooms");
        free(c.px);
        tb_rosmap m;
        tb_rosfloor f;
        convert("rooms", &m, &f, 2);
        check_conversion(&m, &f);
        assert_true(f.n <= NSPP_MAX_OBSTACLES);
        assert_true(f.cuts >= 1); /* the rooms are one hole in the walls around them */
        assert_int_equal(f.specks, 0);
        tb_rosfloor_free(&f);
        tb_rosmap_free(&m);
    }
}

static void test_tb_rosmap_racks_conservative(void **state)
{
    (void)state;
    canvas c = map_racks(14.0, 12.0, 0.1, 4);
    save_map(&c, "racks");
    free(c.px);
    tb_rosmap m;
    tb_rosfloor f;
    convert("racks", &m, &f, 2);
    check_conversion(&m, &f);
    /* 3 racks (the fourth row does not fit) + the walls around the floor, whose one hole
     * (the floor) is cut: 2 pieces. */
    assert_int_equal(f.n, 5);
    assert_int_equal(f.cuts, 1);
    /* A rack is a rectangle: 4 corners after simplification. */
    int rects = 0;
    for (int i = 0; i < f.n; i++)
        rects += f.poly[i].n == 4;
    assert_int_equal(rects, 3);
    tb_rosfloor_free(&f);
    tb_rosmap_free(&m);
}

static void test_tb_rosmap_courtyard_holes_cut(void **state)
{
    (void)state;
    canvas c = map_courtyard(10.0, 10.0, 0.03);
    save_map(&c, "yard");
    free(c.px);
    tb_rosmap m;
    tb_rosfloor f;
    convert("yard", &m, &f, 2);
    check_conversion(&m, &f);
    /* The block around the yard, the walls around the closed store room, the floor's
     * walls around everything: three holes, each cut (the room with a door is no hole). */
    assert_int_equal(f.cuts, 3);
    /* The yard's centre stays free: the block is not filled. */
    double yx, yy;
    tb_rosfloor_to_px(&m, &f, 100.0, -3.5 + 2.75, 1.25 + 10.0 - 2.75, &yx, &yy);
    assert_false(covered(&f, yx, yy));
    tb_rosfloor_free(&f);
    tb_rosmap_free(&m);
}

static void test_tb_rosmap_speckle_dropped_and_reported(void **state)
{
    (void)state;
    canvas c = map_rooms(8.0, 6.0, 0.05);
    speckle(&c, 60, 7);
    save_map(&c, "speck");
    free(c.px);
    tb_rosmap m;
    tb_rosfloor f;
    convert("speck", &m, &f, 2);
    check_conversion(&m, &f);
    assert_true(f.specks >= 40);
    assert_true(f.speck_cells >= f.specks && f.speck_cells <= 2 * f.specks);
    assert_true(f.n <= 16);
    tb_rosfloor_free(&f);
    tb_rosmap_free(&m);
    /* speck_cells 0 keeps every cell: each speck is an obstacle, still covered. */
    convert("speck", &m, &f, 0);
    check_conversion(&m, &f);
    assert_int_equal(f.specks, 0);
    assert_true(f.n >= 40);
    tb_rosfloor_free(&f);
    tb_rosmap_free(&m);
}

/* Diagonal pinches and noisy blobs: the fills keep every polygon simple. */
static void test_tb_rosmap_random_blobs_stay_simple(void **state)
{
    (void)state;
    canvas c = floor_box(6.0, 6.0, 0.05);
    unsigned s = 11;
    for (int i = 0; i < 400; i++) {
        s = s * 1103515245u + 12345u;
        const double x = 1.0 + (s >> 8) % 400 / 100.0;
        s = s * 1103515245u + 12345u;
        const double y = 1.0 + (s >> 8) % 400 / 100.0;
        rect(&c, x, y, x + 0.05 * (1 + i % 3), y + 0.05 * (1 + i % 2), 0);
    }
    save_map(&c, "blobs");
    free(c.px);
    tb_rosmap m;
    tb_rosfloor f;
    convert("blobs", &m, &f, 0);
    check_conversion(&m, &f);
    tb_rosfloor_free(&f);
    tb_rosmap_free(&m);
}

/* A wall with more corners than NSPP_MAX_POLY_VERTICES is cut into pieces. */
static void test_tb_rosmap_vertex_limit_cut(void **state)
{
    (void)state;
    canvas c = floor_box(12.0, 4.0, 0.05);
    for (int i = 0; i < 50; i++) /* a comb: 50 teeth on one wall */
        rect(&c, 1.0 + i * 0.2, 1.0, 1.1 + i * 0.2, 1.6, 0);
    rect(&c, 1.0, 1.6, 11.0, 1.8, 0);
    save_map(&c, "comb");
    free(c.px);
    tb_rosmap m;
    tb_rosfloor f;
    convert("comb", &m, &f, 2);
    check_conversion(&m, &f);
    assert_true(f.cuts >= 2);
    tb_rosfloor_free(&f);
    tb_rosmap_free(&m);
}

/* ------------------------------------------------------------------ YAML */

static const char GOOD_YAML[] = "# a map_saver file\n"
                                "image: 'floor map.pgm'   # quoted, with a blank\n"
                                "resolution: 0.050000\n"
                                "origin:\n  - -12.5\n  - 3.0\n  - 0\n"
                                "negate: 1\n"
                                "occupied_thresh: 0.65\n"
                                "free_thresh: 0.196\n"
                                "mode: scale\n"
                                "extra_key: ignored\n"
                                "nested:\n  a: 1\n";

static void test_tb_rosmap_yaml_fields(void **state)
{
    (void)state;
    tb_rosmap m;
    char err[TB_ERR_MAX] = "";
    assert_int_equal(tb_rosmap_parse_yaml(GOOD_YAML, strlen(GOOD_YAML), "f.yaml", &m, err, sizeof err), 0);
    assert_string_equal(m.image, "floor map.pgm");
    assert_true(fabs(m.resolution_m - 0.05) < 1e-12);
    assert_true(m.origin[0] == -12.5 && m.origin[1] == 3.0 && m.origin[2] == 0.0);
    assert_int_equal(m.negate, 1);
    assert_true(m.occupied_thresh == 0.65 && m.free_thresh == 0.196);
    assert_int_equal(m.mode, TB_ROS_SCALE);
    const char flow[] = "image: a.png\nresolution: 0.1\norigin: [1, 2.5, 0.0]\nnegate: false\n"
                        "occupied_thresh: 0.9\nfree_thresh: 0.1\n";
    assert_int_equal(tb_rosmap_parse_yaml(flow, strlen(flow), "g.yaml", &m, err, sizeof err), 0);
    assert_true(m.origin[0] == 1.0 && m.origin[1] == 2.5);
    assert_int_equal(m.mode, TB_ROS_TRINARY); /* the default */
    assert_int_equal(m.negate, 0);
}

/* Each bad field: one line with the file, the line and the field. */
static void test_tb_rosmap_yaml_bad_fields(void **state)
{
    (void)state;
    static const char base[] = "image: a.pgm\nresolution: 0.05\norigin: [0, 0, 0]\nnegate: 0\n"
                               "occupied_thresh: 0.65\nfree_thresh: 0.196\n";
    static const struct {
        const char *from, *to, *want;
    } cases[] = {
        {"image: a.pgm\n", "", "b.yaml: image: missing"},
        {"resolution: 0.05\n", "", "b.yaml: resolution: missing"},
        {"origin: [0, 0, 0]\n", "", "b.yaml: origin: missing"},
        {"negate: 0\n", "", "b.yaml: negate: missing"},
        {"occupied_thresh: 0.65\n", "", "b.yaml: occupied_thresh: missing"},
        {"free_thresh: 0.196\n", "", "b.yaml: free_thresh: missing"},
        {"image: a.pgm\n", "image: ''\n", "b.yaml:1: image: expected an image file name"},
        {"image: a.pgm\n", "image: 'a.pgm\n", "b.yaml:1: image: unclosed quote"},
        {"resolution: 0.05\n", "resolution: -1\n", "b.yaml:2: resolution: expected a positive number"},
        {"resolution: 0.05\n", "resolution: fine\n", "b.yaml:2: resolution: expected a positive number"},
        {"resolution: 0.05\n", "resolution:\n", "b.yaml:2: resolution: missing value"},
        {"origin: [0, 0, 0]\n", "origin: [0, 0]\n", "b.yaml:3: origin: expected 3 numbers [x, y, yaw], got 2"},
        {"origin: [0, 0, 0]\n", "origin: [0, 0, 0, 1]\n", "b.yaml:3: origin: expected 3 numbers [x, y, yaw], got more"},
        {"origin: [0, 0, 0]\n", "origin: [0, x, 0]\n", "b.yaml:3: origin: expected a number, got 'x' (item 2)"},
        {"origin: [0, 0, 0]\n", "origin: 0\n", "b.yaml:3: origin: expected a sequence"},
        {"origin: [0, 0, 0]\n", "origin: [0, 0, 0.5]\n", "b.yaml:3: origin: yaw 0.5 rad is not supported"},
        {"negate: 0\n", "negate: 2\n", "b.yaml:4: negate: expected 0 or 1"},
        {"occupied_thresh: 0.65\n", "occupied_thresh: 1.5\n", "b.yaml:5: occupied_thresh: expected a probability"},
        {"free_thresh: 0.196\n", "free_thresh: 0.7\n", "b.yaml:6: free_thresh: 0.7 is not below occupied_thresh"},
        {"free_thresh: 0.196\n", "free_thresh: 0.196\nmode: binary\n", "b.yaml:7: mode: expected trinary, scale or raw"},
        {"negate: 0\n", "negate: 0\nnegate: 1\n", "b.yaml:5: negate: duplicate key (first on line 4)"},
        {"negate: 0\n", "negate 0\n", "b.yaml:4: (line): expected 'key: value'"},
        {"negate: 0\n", "negate: 0\n  - 3\n", "b.yaml:5: (line): unexpected indented"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char text[1024], err[TB_ERR_MAX] = "";
        const char *at = strstr(base, cases[i].from);
        assert_non_null(at);
        snprintf(text, sizeof text, "%.*s%s%s", (int)(at - base), base, cases[i].to, at + strlen(cases[i].from));
        tb_rosmap m;
        assert_int_equal(tb_rosmap_parse_yaml(text, strlen(text), "b.yaml", &m, err, sizeof err), 2);
        if (!strstr(err, cases[i].want)) {
            print_error("case %zu: got \"%s\", want \"%s\"\n", i, err, cases[i].want);
            fail();
        }
        assert_null(strchr(err, '\n'));
    }
    char err[TB_ERR_MAX];
    tb_rosmap m;
    assert_int_equal(tb_rosmap_parse_yaml("image: a\0", 9, "n.yaml", &m, err, sizeof err), 2);
    assert_non_null(strstr(err, "NUL byte"));
}

/* ------------------------------------------------------------------ images */

static void write_png(const char *name, int w, int h, int color_type, const uint8_t *data, int ch)
{
    char p[512];
    tpath(p, sizeof p, name);
    FILE *f = fopen(p, "wb");
    assert_non_null(f);
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, NULL, NULL);
    png_infop info = png_create_info_struct(png);
    assert_int_equal(setjmp(png_jmpbuf(png)), 0);
    png_init_io(png, f);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8, color_type, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < h; y++)
        png_write_row(png, (png_const_bytep)(data + (size_t)y * (size_t)w * (size_t)ch));
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    fclose(f);
}

/* The same 4 x 2 picture as P5, P2, 16-bit P5, gray PNG, RGB PNG and RGBA PNG. */
static void test_tb_rosmap_image_formats_agree(void **state)
{
    (void)state;
    static const uint8_t g[8] = {0, 254, 205, 100, 255, 50, 200, 10};
    char p5[64];
    const int k = snprintf(p5, sizeof p5, "P5\n4 2\n255\n");
    memcpy(p5 + k, g, 8);
    write_bytes("a.pgm", p5, (size_t)k + 8);
    write_text("b.pgm", "P2\n# comment\n4 2\n255\n0 254 205 100\n255 50 200 10\n");
    uint8_t p16[64];
    const int k16 = snprintf((char *)p16, sizeof p16, "P5 4 2 65535\n");
    for (int i = 0; i < 8; i++) {
        p16[k16 + 2 * i] = g[i];
        p16[k16 + 2 * i + 1] = g[i];
    }
    write_bytes("c.pgm", p16, (size_t)k16 + 16);
    write_png("d.png", 4, 2, PNG_COLOR_TYPE_GRAY, g, 1);
    uint8_t rgb[24], rgba[32];
    for (int i = 0; i < 8; i++) {
        /* channels averaged: (g-1, g, g+1) -> g (integer mean) */
        rgb[3 * i] = (uint8_t)(g[i] ? g[i] - 1 : 0);
        rgb[3 * i + 1] = g[i];
        rgb[3 * i + 2] = (uint8_t)(g[i] ? (g[i] < 255 ? g[i] + 1 : 255) : 0);
        if (g[i] == 255)
            rgb[3 * i] = 255;
        memcpy(&rgba[4 * i], &rgb[3 * i], 3);
        rgba[4 * i + 3] = 255;
    }
    write_png("e.png", 4, 2, PNG_COLOR_TYPE_RGB, rgb, 3);
    write_png("f.png", 4, 2, PNG_COLOR_TYPE_RGBA, rgba, 4);
    static const char *names[] = {"a.pgm", "b.pgm", "c.pgm", "d.png", "e.png", "f.png"};
    for (int i = 0; i < 6; i++) {
        char p[512], err[TB_ERR_MAX] = "";
        tpath(p, sizeof p, names[i]);
        int w, h;
        uint8_t *gray, *alpha;
        const int rc = tb_rosmap_read_image(p, &w, &h, &gray, &alpha, err, sizeof err);
        if (rc)
            print_error("%s\n", err);
        assert_int_equal(rc, 0);
        assert_int_equal(w, 4);
        assert_int_equal(h, 2);
        for (int j = 0; j < 8; j++) {
            if (gray[j] != g[j])
                print_error("%s pixel %d: %d, want %d\n", names[i], j, gray[j], g[j]);
            assert_int_equal(gray[j], g[j]);
            assert_int_equal(alpha[j], 255);
        }
        free(gray);
        free(alpha);
    }
}

static void test_tb_rosmap_image_bad(void **state)
{
    (void)state;
    static const struct {
        const char *name, *data, *want;
        size_t len;
    } cases[] = {
        {"t1.pgm", "P5\n4 2\n255\nabc", "PGM data: truncated", 0},
        {"t2.pgm", "P5\n4\n", "PGM header: expected width and height", 0},
        {"t3.pgm", "P5\n4 2\n0\n", "PGM header: expected maxval", 0},
        {"t4.pgm", "P5\n0 2\n255\n", "image size 0 x 2", 0},
        {"t5.pgm", "P2\n2 1\n10\n3 11\n", "sample 11 at pixel 1 above maxval 10", 0},
        {"t6.pgm", "P2\n2 2\n255\n1 2 3\n", "PGM data: expected 4 samples, got 3", 0},
        {"t7.ppm", "P6\n1 1\n255\nabc", "PNM type P6 is not supported", 0},
        {"t8.jpg", "\xff\xd8\xff\xe0", "not a PGM (P5 or P2) or PNG image", 0},
        {"t9.png", "\x89PNG\r\n\x1a\n\0\0\0\rIHDR", "PNG:", 0},
        {"ta.pgm", "P5\n99999 99999\n255\n", "larger than", 0},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        write_bytes(cases[i].name, cases[i].data, cases[i].len ? cases[i].len : strlen(cases[i].data) +
                                                                   (cases[i].name[1] == '9' ? 4 : 0));
        char yaml[256], yp[512], err[TB_ERR_MAX] = "";
        snprintf(yaml, sizeof yaml, "image: %s\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                                    "occupied_thresh: 0.65\nfree_thresh: 0.196\n", cases[i].name);
        write_text("img.yaml", yaml);
        tpath(yp, sizeof yp, "img.yaml");
        tb_rosmap m;
        assert_int_equal(tb_rosmap_load(yp, &m, err, sizeof err), 2);
        tb_rosmap_free(&m);
        if (!strstr(err, cases[i].want) || !strstr(err, "img.yaml: image: ") || !strstr(err, cases[i].name)) {
            print_error("case %zu: got \"%s\", want \"%s\"\n", i, err, cases[i].want);
            fail();
        }
    }
    char yp[512], err[TB_ERR_MAX];
    write_text("miss.yaml", "image: nowhere.pgm\nresolution: 0.1\norigin: [0, 0, 0]\nnegate: 0\n"
                            "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
    tpath(yp, sizeof yp, "miss.yaml");
    tb_rosmap m;
    assert_int_equal(tb_rosmap_load(yp, &m, err, sizeof err), 2);
    assert_non_null(strstr(err, "miss.yaml: image: "));
    assert_non_null(strstr(err, "nowhere.pgm: cannot read"));
    tb_rosmap_free(&m);
}

/* map_server's rules: p = (255 - x) / 255 (x / 255 with negate), p > occupied_thresh
 * occupied, p < free_thresh free, else unknown; scale: not opaque is unknown; raw: x is
 * the occupancy in percent (> 100 unknown). */
static void test_tb_rosmap_pixel_semantics(void **state)
{
    (void)state;
    tb_rosmap m;
    memset(&m, 0, sizeof m);
    m.occupied_thresh = 0.65;
    m.free_thresh = 0.196;
    m.mode = TB_ROS_TRINARY;
    assert_int_equal(tb_rosmap_classify(&m, 0, 255), TB_ROS_OCCUPIED);
    assert_int_equal(tb_rosmap_classify(&m, 254, 255), TB_ROS_FREE);
    assert_int_equal(tb_rosmap_classify(&m, 205, 255), TB_ROS_UNKNOWN);
    /* Edges: p = 0.65 exactly is not occupied (strict), x = 89 gives p = 0.6509 > 0.65. */
    assert_int_equal(tb_rosmap_classify(&m, 89, 255), TB_ROS_OCCUPIED);
    assert_int_equal(tb_rosmap_classify(&m, 90, 255), TB_ROS_UNKNOWN);
    /* free: p < 0.196: x = 206 gives p = 0.192; x = 205 gives 0.196... (0.19608 > 0.196) */
    assert_int_equal(tb_rosmap_classify(&m, 206, 255), TB_ROS_FREE);
    assert_int_equal(tb_rosmap_classify(&m, 0, 0), TB_ROS_OCCUPIED); /* alpha unused in trinary */
    m.negate = 1;
    assert_int_equal(tb_rosmap_classify(&m, 0, 255), TB_ROS_FREE);
    assert_int_equal(tb_rosmap_classify(&m, 254, 255), TB_ROS_OCCUPIED);
    m.negate = 0;
    m.mode = TB_ROS_SCALE;
    assert_int_equal(tb_rosmap_classify(&m, 254, 255), TB_ROS_FREE);
    assert_int_equal(tb_rosmap_classify(&m, 254, 254), TB_ROS_UNKNOWN);
    assert_int_equal(tb_rosmap_classify(&m, 128, 255), TB_ROS_UNKNOWN); /* in between: not free */
    m.mode = TB_ROS_RAW;
    m.negate = 1; /* raw ignores negate */
    assert_int_equal(tb_rosmap_classify(&m, 0, 255), TB_ROS_FREE);
    assert_int_equal(tb_rosmap_classify(&m, 100, 255), TB_ROS_OCCUPIED);
    assert_int_equal(tb_rosmap_classify(&m, 50, 255), TB_ROS_UNKNOWN);
    assert_int_equal(tb_rosmap_classify(&m, 255, 255), TB_ROS_UNKNOWN);
    assert_int_equal(tb_rosmap_classify(&m, 101, 255), TB_ROS_UNKNOWN);
}

/* ------------------------------------------------------------------ scenarios */

static tb_scenario sc;
static tb_result res;

static int load_text(const char *name, const char *json, char *err)
{
    char p[512];
    write_text(name, json);
    tpath(p, sizeof p, name);
    err[0] = '\0';
    return tb_scenario_load(p, &sc, err, TB_ERR_MAX);
}

/* "units": "m": positions in the map frame (origin [-3.5, 1.25], y up), radius and speed
 * times px_per_m, heading counter-clockwise -> the picture's clockwise. */
static void test_tb_rosmap_scenario_units_m(void **state)
{
    (void)state;
    canvas c = map_rooms(9.0, 7.0, 0.05);
    save_map(&c, "rooms");
    free(c.px);
    char err[TB_ERR_MAX];
    const int rc = load_text("s.json",
                             "{\"world\": {\"ros_map\": \"rooms.yaml\", \"px_per_m\": 100}, \"units\": \"m\",\n"
                             " \"robots\": [{\"priority\": 1, \"radius\": 0.2, \"start\": [-2.0, 7.0],\n"
                             "   \"goal\": [4.0, 2.75], \"speed\": 0.8, \"heading\": 30}],\n"
                             " \"nspp\": {\"margin\": 0.02}}",
                             err);
    if (rc)
        print_error("%s\n", err);
    assert_int_equal(rc, 0);
    assert_true(sc.import.ros);
    assert_true(sc.import.spacing_auto);
    assert_int_equal(sc.import.gvd_failed, 0);
    assert_true(sc.import.gvd_plans > 20);
    /* Crop: the free cells start at 0.4 m, one cell more is kept: 0.35 m = 7 cells. */
    const double x0 = 0.35, ytop = 7.0 - 0.35;
    assert_true(fabsf(sc.robots[0].start.x - (float)((-2.0 + 3.5 - x0) * 100.0)) < 0.01f);
    assert_true(fabsf(sc.robots[0].start.y - (float)((ytop - (7.0 - 1.25)) * 100.0)) < 0.01f);
    assert_true(fabsf(sc.robots[0].goal.x - (float)((4.0 + 3.5 - x0) * 100.0)) < 0.01f);
    assert_true(fabsf(sc.robots[0].goal.y - (float)((ytop - (2.75 - 1.25)) * 100.0)) < 0.01f);
    assert_true(fabsf(sc.robots[0].radius_px - 20.0f) < 1e-4f);
    assert_true(fabsf(sc.robots[0].speed_px_s - 80.0f) < 1e-3f);
    assert_true(fabsf(sc.robots[0].heading_deg + 30.0f) < 1e-4f);
    assert_true(fabsf(sc.nspp.margin_px - 2.0f) < 1e-4f);
    assert_int_equal(sc.width_px, (int)lround((9.0 - 2 * x0) * 100.0));
    assert_int_equal(sc.n_obstacles, sc.import.polygons);
    assert_true(sc.nspp.cell_px >= 4);
}

static void test_tb_rosmap_scenario_errors(void **state)
{
    (void)state;
    canvas c = map_rooms(9.0, 7.0, 0.05);
    save_map(&c, "rooms");
    free(c.px);
    write_text("bad.yaml", "image: rooms.pgm\nresolution: 0\norigin: [0, 0, 0]\nnegate: 0\n"
                           "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
    static const char robot[] = "\"robots\": [{\"priority\": 1, \"radius\": 0.2, \"start\": [-2, 7], \"goal\": [4, 2.75]}]";
    static const struct {
        const char *world, *extra, *want;
    } cases[] = {
        {"{\"width\": 100, \"height\": 100}", ", \"units\": \"m\"", "$.units: \"m\" needs a map frame"},
        {"{\"ros_map\": \"rooms.yaml\"}", ", \"units\": \"ft\"", "$.units: expected \"m\""},
        {"{\"ros_map\": \"rooms.yaml\", \"width\": 10}", "", "$.world.width: not with ros_map"},
        {"{\"ros_map\": \"rooms.yaml\", \"px_per_n\": 10}", "", "$.world.px_per_n: unknown field"},
        {"{\"ros_map\": 3}", "", "$.world.ros_map: expected the map's YAML file name"},
        {"{\"ros_map\": \"rooms.yaml\", \"px_per_m\": 0}", "", "$.world.px_per_m: expected a number in 1"},
        {"{\"ros_map\": \"rooms.yaml\", \"speck_cells\": 1.5}", "", "$.world.speck_cells: expected an integer"},
        {"{\"ros_map\": \"none.yaml\"}", "", "$.world.ros_map: "},
        {"{\"ros_map\": \"bad.yaml\"}", "", "bad.yaml:2: resolution: expected a positive number"},
    };
    for (size_t i = 0; i < sizeof cases / sizeof cases[0]; i++) {
        char json[1024], err[TB_ERR_MAX];
        snprintf(json, sizeof json, "{\"world\": %s%s, %s}", cases[i].world, cases[i].extra, robot);
        assert_int_equal(load_text("e.json", json, err), 2);
        if (!strstr(err, cases[i].want) || !strstr(err, "e.json: ")) {
            print_error("case %zu: got \"%s\", want \"%s\"\n", i, err, cases[i].want);
            fail();
        }
    }
    /* A robot in a wall after the conversion: the loader's own check, on px. */
    char err[TB_ERR_MAX];
    assert_int_equal(load_text("w.json",
                               "{\"world\": {\"ros_map\": \"rooms.yaml\"}, \"units\": \"m\", \"robots\": [{\"priority\": 1, "
                               "\"radius\": 0.2, \"start\": [1.0, 4.75], \"goal\": [4, 2.75]}]}",
                               err),
                     2);
    assert_non_null(strstr(err, "$.robots[0].start"));
}

/* A goal inside the closed store room: the loader says it is cut off. */
static void test_tb_rosmap_goal_cut_off(void **state)
{
    (void)state;
    canvas c = map_courtyard(10.0, 10.0, 0.05);
    save_map(&c, "cut");
    free(c.px);
    char err[TB_ERR_MAX];
    /* Store room: image x 6.6 ... 8.9, y 1.1 ... 2.9 m; map frame y = 1.25 + 10 - y_image. */
    assert_int_equal(load_text("cut.json",
                               "{\"world\": {\"ros_map\": \"cut.yaml\"}, \"units\": \"m\", \"robots\": [{\"priority\": 1, "
                               "\"radius\": 0.2, \"start\": [-2.0, 6.0], \"goal\": [4.25, 9.25]}]}",
                               err),
                     2);
    assert_non_null(strstr(err, "cut.json: $.robots[0].goal: robot 1: goal"));
    assert_non_null(strstr(err, "cut off"));
}

/* A 0.7 m corridor (robot diameter 0.4 m) between long walls at every resolution: every
 * check plan of the import succeeds and a robot alone, from the top strip round the
 * first wall's end and through the corridor (where a robot at the corridor's mouth once
 * had no route, docs/paper.md#own-site-retry), drives to the bottom strip on Box2D. */
static void test_tb_rosmap_open_corridor_adaptive_spacing(void **state)
{
    (void)state;
    static const double cell_m[3] = {0.03, 0.05, 0.1};
    for (int i = 0; i < 3; i++) {
        canvas c = floor_box(9.0, 4.6, cell_m[i]);
        rect(&c, 0.4, 1.5, 7.5, 1.9, 0); /* wall above the corridor ...       */
        rect(&c, 1.5, 2.6, 8.6, 3.0, 0); /* ... and below: 1.9 ... 2.6 m, 0.7 m */
        save_map(&c, "corr");
        free(c.px);
        char err[TB_ERR_MAX];
        /* From the top strip's left end (image (1.0, 0.95) m) round the first wall's end,
         * back through the corridor and round the second wall to the bottom strip's right
         * end (image (8.0, 3.7) m); map frame y = 1.25 + 4.6 - image y. */
        const int rc = load_text("corr.json",
                                 "{\"world\": {\"ros_map\": \"corr.yaml\"}, \"units\": \"m\", \"robots\": [{\"priority\": 1, "
                                 "\"radius\": 0.2, \"start\": [-2.5, 4.9], \"goal\": [4.5, 2.15]}], \"nspp\": {\"margin\": 0.02}}",
                                 err);
        if (rc)
            print_error("%s\n", err);
        assert_int_equal(rc, 0);
        assert_true(sc.import.spacing_auto);
        /* The import's default: sites half of radius + margin out (docs/paper.md#site-offset). */
        assert_true(sc.nspp.set.site_offset && fabsf(sc.nspp.site_offset_px - 11.0f) < 1e-3f);
        assert_int_equal(sc.import.gvd_failed, 0);
        assert_true(sc.import.gvd_plans > 50);
        tb_run_opts o = tb_run_opts_default();
        o.quiet = 1;
        const int r = tb_run(&sc, &o, &res);
        if (r)
            tb_result_print(stderr, &sc, &res);
        assert_int_equal(r, 0);
        assert_int_equal(res.arrived, 1);
        assert_int_equal(res.collisions.robot_robot + res.collisions.robot_obstacle, 0);
        /* It went through the corridor: about 7 m along each of the three strips. */
        assert_true(res.robots[0].length_px > 1600.0f);
    }
}

/* Corridor widths around the threshold at 0.05 m cells (5 px), for a 0.2 m robot with a
 * 2 cm margin, on grids of 4 and 8 px. The only route from the start (top strip) to the
 * goal (bottom strip) runs through the corridor. The grid's dilation closes every
 * corridor narrower than tb_rosmap_corridor_px (2 (r + m) + (1 + sqrt 2) cell: 0.54 and
 * 0.63 m), the robot-sized ones (>= 2 (r + m) = 0.44 m) included: the loader reports the
 * goal cut off. From one map cell over that bound on (0.60 and 0.70 m), the corridor is
 * open by default: every check plan of the import succeeds and the robot drives through
 * on Box2D with 0 contacts. docs/ros-maps.md#narrow-corridors */
static void test_tb_rosmap_narrowest_corridor(void **state)
{
    (void)state;
    const double cell_m = 0.05, s = 5.0, fit = 2.0 * (20.0 + 2.0);
    static const int grid[2] = {4, 8};
    for (int gi = 0; gi < 2; gi++) {
        const double need = tb_rosmap_corridor_px(20.0, 2.0, grid[gi]);
        assert_true(fabs(need - (44.0 + 2.41421356 * grid[gi])) < 1e-6);
        const int n_grid = (int)ceil(need / s); /* 11 and 13 map cells */
        int first_open = 0;
        for (int n = (int)floor(fit / s) - 1; n <= n_grid + 3; n++) {
            canvas c = floor_box(9.0, 4.6, cell_m);
            const double yb = 1.9 + n * cell_m;
            rect(&c, 0.4, 1.5, 7.5, 1.9, 0);     /* wall above the corridor, open at the right */
            rect(&c, 1.5, yb, 8.6, yb + 0.4, 0); /* wall below it, open at the left */
            save_map(&c, "narrow");
            free(c.px);
            /* Map frame (origin [-3.5, 1.25]): x = image x - 3.5, y = 1.25 + 4.6 - image y. */
            const double gy = 1.25 + 4.6 - 0.5 * (yb + 0.4 + 4.2);
            char json[512], err[TB_ERR_MAX];
            snprintf(json, sizeof json,
                     "{\"world\": {\"ros_map\": \"narrow.yaml\"}, \"units\": \"m\", \"robots\": [{\"priority\": 1, "
                     "\"radius\": 0.2, \"start\": [-2.5, 4.9], \"goal\": [4.5, %.3f]}], "
                     "\"nspp\": {\"margin\": 0.02, \"cell\": %.2f}}",
                     gy, grid[gi] / 100.0);
            const int rc = load_text("narrow.json", json, err);
            if (n < n_grid) {
                if (rc != 2 || !strstr(err, "cut off")) {
                    print_error("grid %d px, corridor %d cells (%.0f px): expected cut off, got %d \"%s\"\n", grid[gi], n,
                                n * s, rc, err);
                    fail();
                }
                continue;
            }
            if (rc)
                print_error("grid %d px, corridor %d cells: %s\n", grid[gi], n, err);
            assert_int_equal(rc, 0);
            assert_int_equal(sc.nspp.cell_px, grid[gi]);
            tb_run_opts o = tb_run_opts_default();
            o.quiet = 1;
            const int r = tb_run(&sc, &o, &res);
            const int open = sc.import.gvd_failed == 0 && r == 0 && res.arrived == 1 &&
                             res.collisions.robot_robot + res.collisions.robot_obstacle == 0 &&
                             res.robots[0].length_px > 1600.0f;
            printf("  grid %d px, corridor %.2f m: %d of %d check plans failed, %s\n", grid[gi], n * cell_m,
                   sc.import.gvd_failed, sc.import.gvd_plans, open ? "driven through, 0 contacts" : "not through");
            first_open = first_open ? first_open : open ? n : 0;
            if (n >= n_grid + 1 && !open) { /* one map cell over the grid's bound */
                tb_result_print(stderr, &sc, &res);
                fail_msg("grid %d px, corridor %d cells: not open", grid[gi], n);
            }
            /* Grid open, GVD not through: the import's check plans say so (its warning). */
            if (!open)
                assert_true(sc.import.gvd_failed > 0);
            assert_int_equal(res.collisions.robot_robot + res.collisions.robot_obstacle, 0);
        }
        assert_true(first_open > 0 && first_open <= n_grid + 1);
    }
}

/* The site budget of the spacing choice (TB_ROS_SITE_BUDGET in the warehouse build, here
 * given directly): within a budget below the paper spacing's sites the first connecting
 * spacing of the list that fits it is taken; with a budget nothing fits, the sparsest
 * spacing that connects (every sparser one leaves check plans failing); below a
 * max_factor, the next denser one. */
static void test_tb_rosmap_site_budget(void **state)
{
    (void)state;
    canvas c = map_rooms(10.0, 8.0, 0.05);
    save_map(&c, "budget");
    free(c.px);
    char err[TB_ERR_MAX];
    const int rc = load_text("budget.json",
                             "{\"world\": {\"ros_map\": \"budget.yaml\"}, \"units\": \"m\", \"robots\": [{\"priority\": 1, "
                             "\"radius\": 0.2, \"start\": [-2.5, 7.9], \"goal\": [5.5, 2.0]}]}",
                             err);
    if (rc)
        print_error("%s\n", err);
    assert_int_equal(rc, 0);
    assert_true(fabsf(sc.nspp.edge_spacing_px - 40.0f) < 1e-3f); /* the paper's 1 diameter */
    const int paper_sites = sc.import.static_sites;
    static const float factors[] = {1.0f, 0.75f, 0.5f, 1.5f, 2.0f, 3.0f, 4.0f, 6.0f, 8.0f, 12.0f, 16.0f};
    /* Pass 1 within a budget below the paper spacing's sites. */
    assert_int_equal(tb_rosmap_choose_spacing(&sc, paper_sites - 1, 1e30f, err, sizeof err), 0);
    assert_true(sc.import.static_sites <= paper_sites - 1);
    assert_true(sc.nspp.edge_spacing_px > 40.0f);
    assert_int_equal(sc.import.gvd_failed, 0);
    /* Below max_factor 1 (what --import-ros does when a placed robot has no path): the
     * list's next denser spacing, 0.75 diameter. */
    assert_int_equal(tb_rosmap_choose_spacing(&sc, NSPP_MAX_SITES, 1.0f - 1e-3f, err, sizeof err), 0);
    assert_true(fabsf(sc.nspp.edge_spacing_px - 30.0f) < 1e-3f);
    assert_int_equal(sc.import.gvd_failed, 0);
    /* Nothing within: the sparsest that connects, on the 0.7 m corridor floor of
     * test_tb_rosmap_open_corridor_adaptive_spacing (the rooms connect at every spacing). */
    c = floor_box(9.0, 4.6, 0.05);
    rect(&c, 0.4, 1.5, 7.5, 1.9, 0);
    rect(&c, 1.5, 2.6, 8.6, 3.0, 0);
    save_map(&c, "budget2");
    free(c.px);
    const int rc2 = load_text("budget2.json",
                              "{\"world\": {\"ros_map\": \"budget2.yaml\"}, \"units\": \"m\", \"robots\": [{\"priority\": 1, "
                              "\"radius\": 0.2, \"start\": [-2.5, 4.9], \"goal\": [4.5, 2.15]}], \"nspp\": {\"margin\": 0.02}}",
                              err);
    if (rc2)
        print_error("%s\n", err);
    assert_int_equal(rc2, 0);
    assert_int_equal(tb_rosmap_choose_spacing(&sc, 1, 1e30f, err, sizeof err), 0);
    assert_int_equal(sc.import.gvd_failed, 0);
    const float chosen = sc.nspp.edge_spacing_px / 40.0f;
    int sparser = 0;
    for (size_t i = 0; i < sizeof factors / sizeof factors[0]; i++) {
        if (!(factors[i] > chosen + 1e-3f))
            continue;
        int plans, failed, sites;
        if (tb_rosmap_gvd_check(&sc, factors[i] * 40.0f, factors[i] * 80.0f, &plans, &failed, &sites) == 0) {
            assert_true(failed > 0);
            sparser++;
        }
    }
    /* The corridor needs corners at most 1.5 diameters apart (2 ... 16 leave it cut). */
    assert_true(chosen <= 1.5f && sparser >= 7);
}

/* Windowed plans on a floor with many static sites (docs/ros-maps.md#limits-measured-today):
 * more than TB_ROS_WINDOW_SITES give nspp.window = TB_ROS_WINDOW_DIAMETERS diameters, a
 * window of the scenario's own is kept, a small floor plans on the full diagram. */
static void test_tb_rosmap_window_on_large_floors(void **state)
{
    (void)state;
    canvas c = map_rooms(10.0, 8.0, 0.05);
    save_map(&c, "win");
    free(c.px);
    char err[TB_ERR_MAX];
    const char *json = "{\"world\": {\"ros_map\": \"win.yaml\"}, \"units\": \"m\", \"robots\": [{\"priority\": 1, "
                       "\"radius\": 0.2, \"start\": [-2.5, 7.9], \"goal\": [5.5, 2.0]}]%s}";
    char text[512];
    snprintf(text, sizeof text, json, "");
    assert_int_equal(load_text("win.json", text, err), 0);
    assert_true(sc.import.static_sites <= TB_ROS_WINDOW_SITES);
    assert_false(sc.nspp.set.window);
    sc.import.static_sites = TB_ROS_WINDOW_SITES + 1; /* as a 40 m floor in the warehouse build */
    tb_rosmap_choose_window(&sc);
#if NSPP_MAX_WINDOW_SITES > 0
    assert_true(sc.nspp.set.window);
    assert_true(fabsf(sc.nspp.window_px - TB_ROS_WINDOW_DIAMETERS * 40.0f) < 1e-3f);
#endif
    /* The scenario's own window (metres, converted) stays. */
    snprintf(text, sizeof text, json, ", \"nspp\": {\"window\": 2.5}");
    assert_int_equal(load_text("win.json", text, err), 0);
    assert_true(sc.nspp.set.window && fabsf(sc.nspp.window_px - 250.0f) < 1e-3f);
    sc.import.static_sites = TB_ROS_WINDOW_SITES + 1;
    tb_rosmap_choose_window(&sc);
    assert_true(fabsf(sc.nspp.window_px - 250.0f) < 1e-3f);
    /* The scenario's own site offset (metres) stays; a bad one is named. */
    snprintf(text, sizeof text, json, ", \"nspp\": {\"site_offset\": 0.05}");
    assert_int_equal(load_text("win.json", text, err), 0);
    assert_true(sc.nspp.set.site_offset && fabsf(sc.nspp.site_offset_px - 5.0f) < 1e-3f);
    snprintf(text, sizeof text, json, ", \"nspp\": {\"site_offset\": -1}");
    assert_int_equal(load_text("win.json", text, err), 2);
    assert_non_null(strstr(err, "$.nspp.site_offset"));
}

/* More polygons than NSPP_MAX_OBSTACLES: named, with the count. */
static void test_tb_rosmap_capacity_obstacles(void **state)
{
    (void)state;
    canvas c = floor_box(12.0, 12.0, 0.1);
    for (int i = 0; i < 9; i++)
        for (int j = 0; j < 9; j++)
            rect(&c, 1.0 + i * 1.2, 1.0 + j * 1.2, 1.5 + i * 1.2, 1.5 + j * 1.2, 0);
    save_map(&c, "pillars");
    free(c.px);
    char err[TB_ERR_MAX];
    assert_int_equal(load_text("p.json",
                               "{\"world\": {\"ros_map\": \"pillars.yaml\"}, \"units\": \"m\", \"robots\": [{\"priority\": 1, "
                               "\"radius\": 0.2, \"start\": [-3, 2], \"goal\": [-3, 3]}]}",
                               err),
                     2);
    assert_non_null(strstr(err, "p.json: $.world.ros_map: "));
    assert_non_null(strstr(err, "converts to 83 polygons (+0 in $.obstacles), more than NSPP_MAX_OBSTACLES (64)"));
}

/* ------------------------------------------------------------------ import CLI, golden */

/* The small map in tests/data/ros/ converts to exactly the stored scenario (polygons,
 * spacing, robots); the picture is written beside it; the result loads and runs clean. */
static void test_tb_rosmap_import_golden(void **state)
{
    (void)state;
    char yaml[512], out[512], png[512], golden[512];
    snprintf(yaml, sizeof yaml, "%s/tests/data/ros/small.yaml", TB_SRCDIR);
    snprintf(golden, sizeof golden, "%s/tests/data/ros/small_golden.json", TB_SRCDIR);
    tpath(out, sizeof out, "small.json");
    tpath(png, sizeof png, "small.png");
    assert_int_equal(run_cli8("--import-ros", yaml, "-o", out, "--robots", "6", "--seed", "2"), 0);
    char *got = slurp(out), *want = slurp(golden);
    assert_non_null(got);
    assert_non_null(want);
    /* The comment names the YAML path as given: compare from "world" on. */
    const char *g = strstr(got, "\"world\""), *w = strstr(want, "\"world\"");
    assert_non_null(g);
    assert_non_null(w);
    if (strcmp(g, w)) {
        print_error("%s differs from %s\n", out, golden);
        fail();
    }
    free(got);
    free(want);
    struct stat st;
    assert_int_equal(stat(png, &st), 0);
    assert_true(st.st_size > 500);
    char err[TB_ERR_MAX];
    assert_int_equal(tb_scenario_load(out, &sc, err, sizeof err), 0);
    assert_int_equal(sc.n_robots, 6);
    tb_run_opts o = tb_run_opts_default();
    o.quiet = 1;
    assert_int_equal(tb_run(&sc, &o, &res), 0);
    assert_int_equal(res.collisions.robot_robot + res.collisions.robot_obstacle, 0);
    assert_int_equal(res.arrived, 6);
}

static void test_tb_rosmap_import_cli_errors(void **state)
{
    (void)state;
    char out[512], png[512], yaml[512];
    tpath(out, sizeof out, "never.json");
    tpath(png, sizeof png, "never.png");
    write_text("cli.yaml", "image: rooms.pgm\nresolution: 0.05\norigin: [0, 0, 0.1]\nnegate: 0\n"
                           "occupied_thresh: 0.65\nfree_thresh: 0.196\n");
    tpath(yaml, sizeof yaml, "cli.yaml");
    assert_int_equal(run_cli("--import-ros", yaml, "-o", out, NULL, NULL), 2);
    assert_int_equal(run_cli("--import-ros", yaml, NULL, NULL, NULL, NULL), 2);
    assert_int_equal(run_cli("--import-ros", yaml, "-o", "x.txt", NULL, NULL), 2);
    assert_int_equal(run_cli("--import-ros", yaml, "-o", out, "--robots", "99"), 2);
    assert_int_equal(run_cli("--import-ros", yaml, "-o", out, "--bogus", "1"), 2);
    struct stat st;
    assert_int_equal(stat(out, &st), -1);
    assert_int_equal(stat(png, &st), -1);
}

/* ------------------------------------------------------------------ Box2D runs */

static void run_floor(const char *stem, int robots, unsigned seed)
{
    char yaml[512], out[512];
    snprintf(yaml, sizeof yaml, "%s/%s.yaml", tmpdir, stem);
    snprintf(out, sizeof out, "%s/%s_run.json", tmpdir, stem);
    char nr[16], sd[16];
    snprintf(nr, sizeof nr, "%d", robots);
    snprintf(sd, sizeof sd, "%u", seed);
    char *argv[] = {"testbed", "--import-ros", yaml, "-o", out, "--robots", nr, "--seed", sd, NULL};
    fflush(stdout);
    assert_int_equal(tb_cli_main(9, argv), 0);
    char err[TB_ERR_MAX];
    assert_int_equal(tb_scenario_load(out, &sc, err, sizeof err), 0);
    tb_run_opts o = tb_run_opts_default();
    o.quiet = 1;
    const int rc = tb_run(&sc, &o, &res);
    if (rc)
        tb_result_print(stderr, &sc, &res);
    assert_int_equal(res.collisions.robot_robot, 0);
    assert_int_equal(res.collisions.robot_obstacle, 0);
    assert_int_equal(res.arrived, robots);
    assert_int_equal(res.capacity_warnings, 0);
    assert_int_equal(rc, 0);
}

static void test_tb_rosmap_box2d_rooms(void **state)
{
    (void)state;
    canvas c = map_rooms(10.0, 8.0, 0.05);
    speckle(&c, 40, 3);
    save_map(&c, "run_rooms");
    free(c.px);
    run_floor("run_rooms", 8, 1);
}

static void test_tb_rosmap_box2d_racks(void **state)
{
    (void)state;
    canvas c = map_racks(10.0, 10.0, 0.1, 3);
    save_map(&c, "run_racks");
    free(c.px);
    run_floor("run_racks", 10, 2);
}

static void test_tb_rosmap_box2d_courtyard(void **state)
{
    (void)state;
    canvas c = map_courtyard(10.0, 10.0, 0.03);
    save_map(&c, "run_yard");
    free(c.px);
    run_floor("run_yard", 6, 3);
}

static void test_tb_rosmap_box2d_open_16(void **state)
{
    (void)state;
    canvas c = map_racks(10.0, 10.0, 0.05, 1);
    save_map(&c, "run_open");
    free(c.px);
    run_floor("run_open", 16, 4);
}

/* The example scenario in maps/ (metres in the map frame of maps/ros/office.yaml). */
static void test_tb_rosmap_box2d_example_office(void **state)
{
    (void)state;
    char err[TB_ERR_MAX] = "";
    const int rc = tb_scenario_load(TB_SRCDIR "/maps/ros_office.json", &sc, err, sizeof err);
    if (rc)
        print_error("%s\n", err);
    assert_int_equal(rc, 0);
    assert_int_equal(sc.n_robots, 8);
    assert_true(sc.import.ros && sc.import.specks > 0 && sc.import.cuts >= 2);
    assert_int_equal(sc.import.gvd_failed, 0);
    tb_run_opts o = tb_run_opts_default();
    o.quiet = 1;
    const int r = tb_run(&sc, &o, &res);
    if (r)
        tb_result_print(stderr, &sc, &res);
    assert_int_equal(res.collisions.robot_robot + res.collisions.robot_obstacle, 0);
    assert_int_equal(res.arrived, 8);
    assert_int_equal(r, 0);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tb_rosmap_yaml_fields),
        cmocka_unit_test(test_tb_rosmap_yaml_bad_fields),
        cmocka_unit_test(test_tb_rosmap_image_formats_agree),
        cmocka_unit_test(test_tb_rosmap_image_bad),
        cmocka_unit_test(test_tb_rosmap_pixel_semantics),
        cmocka_unit_test(test_tb_rosmap_rooms_and_doors_conservative),
        cmocka_unit_test(test_tb_rosmap_racks_conservative),
        cmocka_unit_test(test_tb_rosmap_courtyard_holes_cut),
        cmocka_unit_test(test_tb_rosmap_speckle_dropped_and_reported),
        cmocka_unit_test(test_tb_rosmap_random_blobs_stay_simple),
        cmocka_unit_test(test_tb_rosmap_vertex_limit_cut),
        cmocka_unit_test(test_tb_rosmap_scenario_units_m),
        cmocka_unit_test(test_tb_rosmap_scenario_errors),
        cmocka_unit_test(test_tb_rosmap_goal_cut_off),
        cmocka_unit_test(test_tb_rosmap_open_corridor_adaptive_spacing),
        cmocka_unit_test(test_tb_rosmap_narrowest_corridor),
        cmocka_unit_test(test_tb_rosmap_site_budget),
        cmocka_unit_test(test_tb_rosmap_window_on_large_floors),
        cmocka_unit_test(test_tb_rosmap_capacity_obstacles),
        cmocka_unit_test(test_tb_rosmap_import_golden),
        cmocka_unit_test(test_tb_rosmap_import_cli_errors),
        cmocka_unit_test(test_tb_rosmap_box2d_rooms),
        cmocka_unit_test(test_tb_rosmap_box2d_racks),
        cmocka_unit_test(test_tb_rosmap_box2d_courtyard),
        cmocka_unit_test(test_tb_rosmap_box2d_open_16),
        cmocka_unit_test(test_tb_rosmap_box2d_example_office),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
