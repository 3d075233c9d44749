/* Renderer: a frame has the world's size, and robot, path, obstacle and margin
 * pixels where they must be (row 0 at the top); the PNG has the right header. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render.h"

/* LeakSanitizer: OSMesa (llvmpipe) keeps a few small allocations for the process
 * lifetime; they are not ours. */
const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) { return "leak:libOSMesa.so\nleak:libLLVM\nleak:libgallium\n"; }

static tb_scenario sc;

static const uint8_t *px(const uint8_t *buf, int w, int x, int y) { return buf + ((size_t)y * (size_t)w + (size_t)x) * 4; }

static int near_rgb(const uint8_t *p, int r, int g, int b, int tol)
{
    return abs(p[0] - r) <= tol && abs(p[1] - g) <= tol && abs(p[2] - b) <= tol;
}

static int setup(void **state)
{
    (void)state;
    const char *text = "{\"world\": {\"width\": 400, \"height\": 300},"
                       " \"robots\": [{\"priority\": 1, \"radius\": 20, \"start\": [80, 200], \"goal\": [350, 60]},"
                       "              {\"priority\": 2, \"radius\": 20, \"start\": [340, 240], \"goal\": [60, 60]}],"
                       " \"obstacles\": [{\"polygon\": [[200, 100], [300, 100], [300, 200], [260, 200], [260, 140], [200, 140]]}]}";
    char err[TB_ERR_MAX];
    assert_int_equal(tb_scenario_parse(text, strlen(text), "render.json", &sc, err, sizeof err), 0);
    return 0;
}

static void make_frame(tb_frame *f, tb_frame_robot rb[2], nspp_point path[3])
{
    memset(f, 0, sizeof *f);
    memset(rb, 0, 2 * sizeof *rb);
    path[0] = (nspp_point){80, 200};
    path[1] = (nspp_point){80, 270};
    path[2] = (nspp_point){380, 270};
    rb[0] = (tb_frame_robot){.pos = {80, 200}, .heading_rad = 1.5708f, .radius_px = 20, .number = 1,
                             .goal = {350, 60}, .path = path, .path_n = 3, .sector_r_px = 90, .sector_half_rad = 0.785f};
    rb[1] = (tb_frame_robot){.pos = {340, 240}, .heading_rad = 3.1416f, .radius_px = 20, .number = 2, .goal = {60, 60}};
    f->robots = rb;
    f->n_robots = 2;
    f->collisions = 0;
    f->time_s = 1.5f;
}

static void test_tb_render_frame_pixels_where_they_belong(void **state)
{
    (void)state;
    char err[256];
    tb_renderer *r = tb_render_new(&sc, 22.0f, err, sizeof err);
    if (!r)
        print_error("%s\n", err);
    assert_non_null(r);
    tb_frame f;
    tb_frame_robot rb[2];
    nspp_point path[3];
    make_frame(&f, rb, path);
    tb_render_frame(r, &f);
    int w = 0, h = 0;
    const uint8_t *b = tb_render_pixels(r, &w, &h);
    assert_int_equal(w, 400);
    assert_int_equal(h, 300);

    uint8_t c1[3], c2[3];
    tb_render_robot_rgb(1, c1);
    tb_render_robot_rgb(2, c2);
    /* Robot bodies (away from the heading tick and the outline). */
    assert_true(near_rgb(px(b, w, 72, 195), c1[0], c1[1], c1[2], 8));
    assert_true(near_rgb(px(b, w, 345, 232), c2[0], c2[1], c2[2], 8));
    /* Planned path: the horizontal run at y = 270 is green. */
    const uint8_t *p = px(b, w, 200, 270);
    assert_true(p[1] > p[0] + 60 && p[1] > p[2] + 60);
    /* Obstacle (concave: the notch at (230, 170) is not obstacle). */
    assert_true(near_rgb(px(b, w, 280, 180), 46, 51, 64, 6));
    assert_true(near_rgb(px(b, w, 220, 120), 46, 51, 64, 6));
    assert_false(near_rgb(px(b, w, 225, 185), 46, 51, 64, 30));
    /* Dilated margin: 10 px above the top edge, light blue-grey, not white. */
    assert_true(near_rgb(px(b, w, 250, 90), 219, 227, 240, 6));
    /* ... and 30 px above it, free white space. */
    assert_true(near_rgb(px(b, w, 250, 70), 255, 255, 255, 3));
    /* Boundary margin band along the left wall. */
    assert_true(near_rgb(px(b, w, 5, 150), 219, 227, 240, 6));
    /* The robot number above robot 2 is drawn in black somewhere in its label box. */
    int dark = 0;
    for (int y = 202; y < 218; y++)
        for (int x = 330; x < 350; x++)
            dark += px(b, w, x, y)[0] < 40 && px(b, w, x, y)[1] < 40 && px(b, w, x, y)[2] < 40;
    assert_true(dark >= 5);
    /* Collision counter text in the top-left corner. */
    dark = 0;
    for (int y = 8; y < 23; y++)
        for (int x = 10; x < 150; x++)
            dark += px(b, w, x, y)[0] < 60 && px(b, w, x, y)[2] < 60;
    assert_true(dark > 40);

    const char *png = "build/test_tb_render.png";
    FILE *fp = fopen(png, "rb");
    if (fp)
        fclose(fp);
    if (tb_render_write_png(r, png) != 0)
        png = "/tmp/test_tb_render.png", assert_int_equal(tb_render_write_png(r, png), 0);
    uint8_t hdr[24];
    fp = fopen(png, "rb");
    assert_non_null(fp);
    assert_int_equal(fread(hdr, 1, 24, fp), 24);
    fclose(fp);
    assert_memory_equal(hdr, "\x89PNG\r\n\x1a\n", 8);
    assert_int_equal((hdr[16] << 24) | (hdr[17] << 16) | (hdr[18] << 8) | hdr[19], 400);
    assert_int_equal((hdr[20] << 24) | (hdr[21] << 16) | (hdr[22] << 8) | hdr[23], 300);
    tb_render_free(r);
}

static void test_tb_render_circle_world_outside_is_dark(void **state)
{
    (void)state;
    tb_scenario c = sc;
    c.circle = 1;
    c.n_obstacles = 0;
    char err[256];
    tb_renderer *r = tb_render_new(&c, 22.0f, err, sizeof err);
    assert_non_null(r);
    tb_frame f;
    tb_frame_robot rb[2];
    nspp_point path[3];
    make_frame(&f, rb, path);
    f.n_robots = 0;
    tb_render_frame(r, &f);
    int w, h;
    const uint8_t *b = tb_render_pixels(r, &w, &h);
    assert_true(near_rgb(px(b, w, 395, 295), 89, 89, 97, 4)); /* corner: outside the circle */
    assert_true(near_rgb(px(b, w, 200, 150), 255, 255, 255, 3)); /* centre */
    assert_true(near_rgb(px(b, w, 200, 290), 219, 227, 240, 6)); /* inside the boundary margin */
    tb_render_free(r);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tb_render_frame_pixels_where_they_belong),
        cmocka_unit_test(test_tb_render_circle_world_outside_is_dark),
    };
    return cmocka_run_group_tests(tests, setup, NULL);
}
