/* Testbed physics: polygon decomposition and Box2D contact counting. */
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <setjmp.h>
#include <cmocka.h>

#include <math.h>

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#include "physics.h"

#define N(a) ((int)(sizeof(a) / sizeof((a)[0])))

static int64_t orient(nspp_point a, nspp_point b, nspp_point c)
{
    return (int64_t)(b.x - a.x) * (c.y - a.y) - (int64_t)(b.y - a.y) * (c.x - a.x);
}

/* Every piece: 3..8 vertices, strictly convex, counter-clockwise, vertices taken from
 * the polygon; the pieces' areas add up to the polygon's exactly. */
static void check_decomposition(const nspp_point *poly, int n, int expect_min_pieces)
{
    tb_convex pieces[64];
    const int k = tb_decompose(poly, n, pieces, N(pieces));
    assert_true(k >= expect_min_pieces);
    int64_t sum = 0;
    for (int p = 0; p < k; p++) {
        const tb_convex *c = &pieces[p];
        assert_in_range(c->n, 3, TB_CONVEX_MAX);
        for (int i = 0; i < c->n; i++) {
            assert_true(orient(c->v[i], c->v[(i + 1) % c->n], c->v[(i + 2) % c->n]) > 0);
            int found = 0;
            for (int j = 0; j < n; j++)
                found |= poly[j].x == c->v[i].x && poly[j].y == c->v[i].y;
            assert_true(found);
        }
        sum += tb_area2(c->v, c->n);
    }
    const int64_t a = tb_area2(poly, n);
    assert_true(sum == (a < 0 ? -a : a));

    /* Box2D accepts every piece (its asserts would abort the process). */
    tb_physics *ph = tb_physics_new(2000.0f, 2000.0f, 0);
    assert_non_null(ph);
    assert_int_equal(tb_physics_add_obstacle(ph, poly, n), k);
    tb_physics_step(ph, 0.038f);
    tb_physics_free(ph);
}

static void test_tb_physics_decompose_l_shape(void **state)
{
    (void)state;
    const nspp_point l[] = {{100, 100}, {300, 100}, {300, 160}, {160, 160}, {160, 400}, {100, 400}};
    check_decomposition(l, N(l), 2);
}

static void test_tb_physics_decompose_u_shape_clockwise(void **state)
{
    (void)state;
    /* Clockwise in the y-up sense: the decomposition must not depend on winding. */
    const nspp_point u[] = {{100, 100}, {100, 400}, {400, 400}, {400, 100},
                            {340, 100}, {340, 340}, {160, 340}, {160, 100}};
    check_decomposition(u, N(u), 3);
}

static void test_tb_physics_decompose_star(void **state)
{
    (void)state;
    nspp_point s[10];
    for (int i = 0; i < 10; i++) {
        const double r = (i % 2) ? 60.0 : 150.0, t = 2.0 * M_PI * i / 10.0;
        s[i].x = 500 + (int32_t)lround(r * cos(t));
        s[i].y = 500 + (int32_t)lround(r * sin(t));
    }
    check_decomposition(s, N(s), 5);
}

static void test_tb_physics_decompose_convex_12gon_splits(void **state)
{
    (void)state;
    nspp_point g[12];
    for (int i = 0; i < 12; i++) {
        const double t = 2.0 * M_PI * i / 12.0;
        g[i].x = 500 + (int32_t)lround(200.0 * cos(t));
        g[i].y = 500 + (int32_t)lround(200.0 * sin(t));
    }
    check_decomposition(g, N(g), 2); /* more than 8 vertices: Box2D needs two pieces */
}

static void test_tb_physics_decompose_collinear_vertices(void **state)
{
    (void)state;
    const nspp_point r[] = {{0, 0}, {100, 0}, {200, 0}, {200, 100}, {100, 100}, {0, 100}};
    tb_convex pieces[8];
    assert_int_equal(tb_decompose(r, N(r), pieces, 8), 1);
    assert_int_equal(pieces[0].n, 4);
    check_decomposition(r, N(r), 1);
}

static void test_tb_physics_decompose_degenerate_rejected(void **state)
{
    (void)state;
    const nspp_point line[] = {{0, 0}, {100, 0}, {200, 0}};
    tb_convex pieces[8];
    assert_int_equal(tb_decompose(line, N(line), pieces, 8), -1);
    const nspp_point bowtie[] = {{0, 0}, {100, 100}, {100, 0}, {0, 100}};
    assert_int_equal(tb_decompose(bowtie, N(bowtie), pieces, 8), -1);
}

static void run(tb_physics *ph, int ticks, const float *vl, const float *vr, int n)
{
    for (int t = 0; t < ticks; t++) {
        for (int i = 0; i < n; i++)
            tb_physics_drive(ph, i, vl[i], vr[i], 20.0f);
        tb_physics_step(ph, 0.038f);
    }
}

static void test_tb_physics_head_on_robots_count_one_collision(void **state)
{
    (void)state;
    tb_physics *ph = tb_physics_new(880.0f, 880.0f, 0);
    const nspp_vec a = {300.0f, 440.0f}, b = {500.0f, 440.0f};
    assert_int_equal(tb_physics_add_robot(ph, a, 0.0f, 20.0f), 0);
    assert_int_equal(tb_physics_add_robot(ph, b, (float)M_PI, 20.0f), 1);
    const float v[2] = {100.0f, 100.0f};
    run(ph, 100, v, v, 2); /* they meet after ~0.8 s and keep pushing for 3 s */
    const tb_collisions c = tb_physics_collisions(ph);
    assert_int_equal(c.robot_robot, 1);
    assert_int_equal(c.robot_obstacle, 0);
    const nspp_vec pa = tb_physics_robot_pos(ph, 0), pb = tb_physics_robot_pos(ph, 1);
    assert_true(fabsf(pb.x - pa.x) > 35.0f); /* solid: they did not pass through */
    tb_physics_free(ph);
}

static void test_tb_physics_robot_into_wall_counts_one_obstacle(void **state)
{
    (void)state;
    tb_physics *ph = tb_physics_new(880.0f, 880.0f, 0);
    const nspp_vec a = {100.0f, 440.0f};
    tb_physics_add_robot(ph, a, (float)M_PI, 20.0f);
    const float v[1] = {100.0f};
    run(ph, 80, v, v, 1);
    const tb_collisions c = tb_physics_collisions(ph);
    assert_int_equal(c.robot_obstacle, 1);
    assert_int_equal(c.robot_wall, 1);
    assert_int_equal(c.robot_robot, 0);
    assert_true(tb_physics_robot_pos(ph, 0).x > 15.0f);
    tb_physics_free(ph);
}

static void test_tb_physics_inner_corner_of_concave_obstacle_counts_once(void **state)
{
    (void)state;
    /* The robot drives diagonally into the inner corner of an L: it touches two convex
     * pieces of one body, which is one collision. */
    tb_physics *ph = tb_physics_new(880.0f, 880.0f, 0);
    const nspp_point l[] = {{100, 100}, {600, 100}, {600, 200}, {200, 200}, {200, 600}, {100, 600}};
    assert_true(tb_physics_add_obstacle(ph, l, N(l)) >= 2);
    const nspp_vec a = {400.0f, 400.0f};
    tb_physics_add_robot(ph, a, (float)(-0.75 * M_PI), 20.0f);
    const float v[1] = {100.0f};
    run(ph, 120, v, v, 1);
    const tb_collisions c = tb_physics_collisions(ph);
    assert_int_equal(c.robot_obstacle, 1);
    assert_int_equal(c.robot_wall, 0);
    tb_physics_free(ph);
}

static void test_tb_physics_mover_hits_parked_robot(void **state)
{
    (void)state;
    tb_physics *ph = tb_physics_new(880.0f, 880.0f, 1);
    const nspp_vec r = {440.0f, 440.0f}, m0 = {300.0f, 440.0f};
    tb_physics_add_robot(ph, r, 0.0f, 20.0f);
    tb_physics_add_mover(ph, m0, 25.0f);
    for (int t = 0; t < 60; t++) {
        const nspp_vec target = {300.0f + 3.0f * (float)(t + 1), 440.0f};
        tb_physics_drive(ph, 0, 0.0f, 0.0f, 20.0f);
        tb_physics_move_mover(ph, 0, target, 0.038f);
        tb_physics_step(ph, 0.038f);
    }
    const tb_collisions c = tb_physics_collisions(ph);
    assert_int_equal(c.robot_mover, 1);
    assert_int_equal(c.robot_obstacle, 1);
    assert_true(fabsf(tb_physics_mover_pos(ph, 0).x - 480.0f) < 1.0f);
    tb_physics_free(ph);
}

static void test_tb_physics_wheel_speeds_turn_and_drive(void **state)
{
    (void)state;
    tb_physics *ph = tb_physics_new(880.0f, 880.0f, 0);
    const nspp_vec a = {440.0f, 440.0f};
    tb_physics_add_robot(ph, a, 0.0f, 20.0f);
    /* vr = -vl = 20 px/s, l = 20: w = 1 rad/s for 0.38 s -> 0.38 rad, no translation. */
    const float vl[1] = {-20.0f}, vr[1] = {20.0f};
    run(ph, 10, vl, vr, 1);
    assert_float_equal(tb_physics_robot_heading(ph, 0), 0.38f, 1e-3f);
    assert_float_equal(tb_physics_robot_pos(ph, 0).x, 440.0f, 1e-2f);
    /* Straight: 100 px/s for 1.9 s along the heading. */
    const float v[1] = {100.0f};
    run(ph, 50, v, v, 1);
    const nspp_vec p = tb_physics_robot_pos(ph, 0);
    assert_float_equal(p.x, 440.0f + 190.0f * cosf(0.38f), 0.5f);
    assert_float_equal(p.y, 440.0f + 190.0f * sinf(0.38f), 0.5f);
    tb_physics_free(ph);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_tb_physics_decompose_l_shape),
        cmocka_unit_test(test_tb_physics_decompose_u_shape_clockwise),
        cmocka_unit_test(test_tb_physics_decompose_star),
        cmocka_unit_test(test_tb_physics_decompose_convex_12gon_splits),
        cmocka_unit_test(test_tb_physics_decompose_collinear_vertices),
        cmocka_unit_test(test_tb_physics_decompose_degenerate_rejected),
        cmocka_unit_test(test_tb_physics_head_on_robots_count_one_collision),
        cmocka_unit_test(test_tb_physics_robot_into_wall_counts_one_obstacle),
        cmocka_unit_test(test_tb_physics_inner_corner_of_concave_obstacle_counts_once),
        cmocka_unit_test(test_tb_physics_mover_hits_parked_robot),
        cmocka_unit_test(test_tb_physics_wheel_speeds_turn_and_drive),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
