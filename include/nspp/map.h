/// @file map.h
/// The floor layout and one robot's view of it: workspace shape, static obstacle
/// polygons, planned paths, and the disks (moving obstacles, higher-priority robots) a
/// robot plans around. Shared by the planner's stages (gvd, planner) and the fleet.
#ifndef NSPP_MAP_H
#define NSPP_MAP_H

#include <nspp/types.h>

/// Shape of the workspace boundary.
typedef enum nspp_world_shape {
    NSPP_WORLD_RECT = 0,  ///< the map's bounds rectangle
    NSPP_WORLD_CIRCLE = 1 ///< the circle inscribed in the bounds (centre of bounds, radius min(w, h) / 2)
} nspp_world_shape;

/// A static obstacle: a simple polygon, convex or concave, either winding.
typedef struct nspp_polygon {
    const nspp_point *v; ///< vertices, caller-owned (may live in flash)
    int n;               ///< vertex count, 3 ... NSPP_MAX_POLY_VERTICES
} nspp_polygon;

/// The static floor layout. Arrays stay owned by the caller and must outlive every
/// planner and fleet built from the map.
typedef struct nspp_map {
    nspp_rect bounds;        ///< world rectangle, px
    nspp_world_shape shape;  ///< boundary shape
    const nspp_polygon *obstacles;
    int n_obstacles;         ///< 0 ... NSPP_MAX_OBSTACLES
} nspp_map;

/// A planned path: p[0] is the start, p[n-1] the target.
typedef struct nspp_path {
    nspp_point p[NSPP_MAX_PATH];
    int n; ///< 0 when there is no path
} nspp_path;

/// What one robot sees besides the static map (paper §3.1, Fig. 4): moving obstacles
/// and every higher-priority robot, as disks with *their own* radius (the planner adds
/// this robot's radius and the margin).
typedef struct nspp_view {
    const nspp_disk *disks;
    int n_disks;            ///< 0 ... NSPP_MAX_DISKS
    const nspp_path *prev;  ///< this robot's previous plan, for hysteresis; may be NULL
} nspp_view;

#endif /* NSPP_MAP_H */
