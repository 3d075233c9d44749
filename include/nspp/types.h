/// @file types.h
/// Basic types of libnspp: points, vectors, rectangles, status codes, the assert hook.
/// Units: pixels (px) and seconds unless a name says otherwise.
#ifndef NSPP_TYPES_H
#define NSPP_TYPES_H

#include <stdbool.h>
#include <stddef.h>
#include <stdint.h>

#include <nspp/config.h>

/// Integer point in pixels. Sites, polygon vertices, path points and grid queries use
/// it, so every topological decision can be made with exact integer arithmetic.
typedef struct nspp_point {
    int32_t x, y;
} nspp_point;

/// Floating-point vector in pixels (positions of robots, Voronoi vertices).
typedef struct nspp_vec {
    float x, y;
} nspp_vec;

/// Closed axis-aligned rectangle [x0, x1] x [y0, y1] in pixels; x0 < x1, y0 < y1.
typedef struct nspp_rect {
    int32_t x0, y0, x1, y1;
} nspp_rect;

/// Disk: a round obstacle or a robot body, in pixels.
typedef struct nspp_disk {
    nspp_vec c;
    float r;
} nspp_disk;

/// Result of every fallible call. Negative values are errors.
typedef enum nspp_status {
    NSPP_OK = 0,
    NSPP_ERR_INVALID = -1,  ///< data the caller could not pre-check: NaN, point outside map, bad polygon
    NSPP_ERR_CAPACITY = -2, ///< input exceeds a compile-time capacity (config.h)
    NSPP_ERR_NO_PATH = -3,  ///< the goal cannot be reached in this view (yet)
    NSPP_ERR_RANGE = -4     ///< a coordinate outside the range an exact predicate supports
} nspp_status;

/// Name of a status ("NSPP_OK", "NSPP_ERR_CAPACITY", ...); "NSPP_ERR_UNKNOWN" for others.
/// Never NULL; the string is static.
const char *nspp_status_str(nspp_status s);

/// Programmer errors (NULL pointers, a count that contradicts its array) are checked
/// with NSPP_ASSERT. Define it before including any nspp header to route it elsewhere.
/// Under NSPP_UNIT_TESTING it calls cmocka's mock_assert; by default it traps.
/// A def (`nspp_<module>_def`) is not asserted on: nothing can tell a def made by its
/// `_def_default()` function from one filled by hand, so start from the default (new
/// fields then get their defaults); the calls that validate a def return
/// NSPP_ERR_INVALID for out-of-range fields (nspp_fleet_init, nspp_planner_init,
/// nspp_avoid_def_validate).
#ifndef NSPP_ASSERT
#if defined(NSPP_UNIT_TESTING)
void mock_assert(const int result, const char *const expression, const char *const file, const int line);
#define NSPP_ASSERT(c) mock_assert((int)(c), #c, __FILE__, __LINE__)
#elif defined(NSPP_NO_ASSERT)
#define NSPP_ASSERT(c) ((void)0)
#else
#define NSPP_ASSERT(c) \
    do {                   \
        if (!(c))          \
            __builtin_trap(); \
    } while (0)
#endif
#endif

/// pi in single precision (M_PI is not part of C11).
#define NSPP_PI 3.14159265358979323846f

#endif /* NSPP_TYPES_H */
