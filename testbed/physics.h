/* Box2D physics for the testbed, behind a C header (the implementation is C++,
 * testbed/physics.cpp). Units at this interface are pixels, seconds and radians;
 * inside, 100 px = 1 m (TB_PX_PER_M). Robots are dynamic circles whose linear and
 * angular velocity are set from wheel speeds every tick; static obstacles are
 * decomposed into convex pieces of at most 8 vertices; the workspace boundary is a
 * ring of two-sided edges; moving obstacles are kinematic circles. A contact
 * listener counts collisions as body pairs that begin touching. */
#ifndef TB_PHYSICS_H
#define TB_PHYSICS_H

#include <nspp/types.h>

#ifdef __cplusplus
extern "C" {
#endif

#define TB_PX_PER_M 100.0f
/* Box2D's b2_maxPolygonVertices. */
#define TB_CONVEX_MAX 8
/* Segments of the polygonal approximation of a circular workspace. */
#define TB_CIRCLE_SEGMENTS 96

/* One convex piece of a decomposed polygon: counter-clockwise (positive signed area
 * in the x-right/y-up sense of nspp_geom_orient), no collinear vertices, 3..8 vertices. */
typedef struct tb_convex {
    int n;
    nspp_point v[TB_CONVEX_MAX];
} tb_convex;

/* Decompose a simple polygon (either winding, convex or concave, collinear vertices
 * allowed) into convex pieces: ear clipping, then greedy merging of neighbours while
 * the union stays convex with at most 8 vertices. Writes at most `max` pieces.
 * Returns the piece count, or -1 when the polygon is degenerate or `max` is too small.
 * O(n^3) for n vertices (n <= NSPP_MAX_POLY_VERTICES). */
int tb_decompose(const nspp_point *poly, int n, tb_convex *out, int max);

/* Twice the signed area of a polygon, exact. */
int64_t tb_area2(const nspp_point *poly, int n);

typedef enum tb_body_kind {
    TB_BODY_ROBOT = 0,
    TB_BODY_OBSTACLE = 1, /* static polygon */
    TB_BODY_WALL = 2,     /* workspace boundary */
    TB_BODY_MOVER = 3     /* moving obstacle */
} tb_body_kind;

typedef struct tb_collisions {
    int robot_robot;     /* robot pairs that began touching */
    int robot_obstacle;  /* robot with a static polygon, the boundary or a mover */
    int robot_wall;      /* ... of which the workspace boundary */
    int robot_mover;     /* ... of which a moving obstacle */
} tb_collisions;

/* One robot contact that began or ended (the contact listener, de-duplicated by body
 * pair). Two robots: `robot` is the lower index, other_index the higher. */
typedef struct tb_contact {
    int begin;           /* 1: began touching, 0: came apart */
    int robot;           /* robot index (the order robots were added) */
    tb_body_kind other;  /* what it touched */
    int other_index;     /* robot j, obstacle k (order added), mover m; 0 for the boundary */
    nspp_vec point_px;   /* begin: centre of Box2D's world-manifold points; end: where it began */
} tb_contact;

typedef struct tb_physics tb_physics;

/* New world of width x height px; circle != 0 gives a circular boundary inscribed in
 * that rectangle (centre w/2, h/2, radius min(w, h)/2), else the rectangle. NULL on
 * allocation failure. */
tb_physics *tb_physics_new(float width_px, float height_px, int circle);
void tb_physics_free(tb_physics *ph);

/* Add a static polygon obstacle. Returns the number of convex pieces (> 0), or -1
 * when it could not be decomposed (then it is added as two-sided edges, still solid
 * for collisions, and -1 only reports that). */
int tb_physics_add_obstacle(tb_physics *ph, const nspp_point *poly, int n);

/* Add a robot (dynamic circle) at pos with heading. Returns its index (0, 1, ...). */
int tb_physics_add_robot(tb_physics *ph, nspp_vec pos_px, float heading_rad, float radius_px);

/* Add a moving obstacle (kinematic circle). Returns its index. */
int tb_physics_add_mover(tb_physics *ph, nspp_vec pos_px, float radius_px);

/* Drive robot i for the next step: v = (vr + vl)/2, w = (vr - vl)/(2 l), l = half axle. */
void tb_physics_drive(tb_physics *ph, int i, float vl_px_s, float vr_px_s, float half_axle_px);

/* Give mover k the velocity that brings it to `target` in dt. */
void tb_physics_move_mover(tb_physics *ph, int k, nspp_vec target_px, float dt);

/* Advance the world by dt seconds (8 velocity, 3 position iterations). */
void tb_physics_step(tb_physics *ph, float dt);

nspp_vec tb_physics_robot_pos(const tb_physics *ph, int i);
float tb_physics_robot_heading(const tb_physics *ph, int i);
nspp_vec tb_physics_robot_vel(const tb_physics *ph, int i);
nspp_vec tb_physics_mover_pos(const tb_physics *ph, int k);

tb_collisions tb_physics_collisions(const tb_physics *ph);

/* The robot contacts that began or ended since the last call, in Box2D's order (during
 * tb_physics_step). Writes at most max to out, returns how many there were, forgets them. */
int tb_physics_take_contacts(tb_physics *ph, tb_contact *out, int max);

#ifdef __cplusplus
}
#endif

#endif
