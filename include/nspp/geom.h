/// @file geom.h
/// Exact integer predicates and float distances on points, segments and polygons.
/// Integer predicates are exact for |coordinate| <= NSPP_GEOM_MAX_COORD.
#ifndef NSPP_GEOM_H
#define NSPP_GEOM_H

#include <nspp/types.h>

/// Largest |x| or |y| for which the integer predicates below are exact (2^30:
/// differences fit 31 bits, their products 62 bits).
#define NSPP_GEOM_MAX_COORD (1L << 30)

/// Twice the signed area of triangle (a, b, c): > 0 when c is left of a->b
/// (counter-clockwise in a y-up frame), < 0 right, 0 collinear. Exact.
int64_t nspp_geom_orient(nspp_point a, nspp_point b, nspp_point c);

/// How two closed segments meet.
typedef enum nspp_isect {
    NSPP_ISECT_NONE = 0,  ///< no common point
    NSPP_ISECT_TOUCH = 1, ///< they share a point, but not by crossing (endpoint on the other, collinear overlap)
    NSPP_ISECT_PROPER = 2 ///< they cross at one point interior to both
} nspp_isect;

/// Classify the intersection of segments [a, b] and [c, d]. Exact. Degenerate
/// segments (a == b) are points.
nspp_isect nspp_geom_segments_intersect(nspp_point a, nspp_point b, nspp_point c, nspp_point d);

/// Where p lies relative to a simple polygon (convex or concave, either winding):
/// 1 strictly inside, 0 outside, -1 on the boundary. Exact. O(n).
int nspp_geom_point_in_polygon(const nspp_point *poly, int n, nspp_point p);

/// Same as nspp_geom_point_in_polygon for a float point: 1 inside, 0 outside
/// (points on the boundary may go either way). Float crossing test, O(n).
int nspp_geom_point_in_polygon_f(const nspp_point *poly, int n, nspp_vec p);

/// Euclidean distance from p to the closed segment [a, b], px.
float nspp_geom_dist_point_segment(nspp_vec p, nspp_vec a, nspp_vec b);

/// Distance from p to the polygon's region: 0 inside or on the boundary, else the
/// distance to the nearest edge, px. O(n). INFINITY for n <= 0.
float nspp_geom_dist_point_polygon(nspp_vec p, const nspp_point *poly, int n);

/// Shortest distance between the closed segments [a, b] and [c, d], px.
float nspp_geom_dist_segment_segment(nspp_vec a, nspp_vec b, nspp_vec c, nspp_vec d);

/// Signed area of a polygon, px^2: > 0 counter-clockwise in a y-up frame. The sum is
/// exact (128-bit accumulator); only the final conversion to float rounds. 0 for n < 3.
float nspp_geom_polygon_area(const nspp_point *poly, int n);

/// Check that a polygon is usable as an obstacle: n >= 3, n <= NSPP_MAX_POLY_VERTICES,
/// coordinates within NSPP_GEOM_MAX_COORD, no repeated consecutive vertex, non-zero area,
/// no two non-adjacent edges meeting and no adjacent edges overlapping (simple polygon).
/// Checks run in that order; all exact. O(n^2).
/// Returns NSPP_OK, NSPP_ERR_INVALID (fewer than 3 vertices, zero-length edge, zero area,
/// self-intersecting or self-touching),
/// NSPP_ERR_CAPACITY (more than NSPP_MAX_POLY_VERTICES), NSPP_ERR_RANGE (coordinates).
nspp_status nspp_geom_polygon_validate(const nspp_point *poly, int n);

/// Float vector of an integer point.
static inline nspp_vec nspp_vec_of(nspp_point p)
{
    nspp_vec v = {(float)p.x, (float)p.y};
    return v;
}

#endif /* NSPP_GEOM_H */
