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
    NSPP_ERR_RANGE = -4,    ///< a coordinate outside the range an exact predicate supports
    NSPP_ERR_CONFIG = -5    ///< caller and library disagree on a struct's size: compiled with other
                            ///< capacities or switches (config.h) or other headers
} nspp_status;

/// Name of a status ("NSPP_OK", "NSPP_ERR_CAPACITY", ...); "NSPP_ERR_UNKNOWN" for others.
/// Never NULL; the string is static.
const char *nspp_status_str(nspp_status s);

/// Configuration check of an entry point that takes a caller-owned workspace whose size
/// depends on config.h. Three parts (docs/integrating.md#what-happens-on-a-mismatch):
/// - the header declares the function with one more parameter, `size_t sizeof_<type>`,
///   and a macro of the same name that passes NSPP_CONFIG_SIZEOF(<type>), the size as
///   the caller's compiler sees it;
/// - the library's definition names the function in parentheses, so the macro does not
///   apply, and starts with NSPP_CONFIG_CHECK(<type>, sizeof_<type>): a different size
///   returns NSPP_ERR_CONFIG before anything is written;
/// - NSPP_CONFIG_SIZEOF also makes the caller's code refer to NSPP_CONFIG_SYMBOL
///   (config.h) with a relocation that emits no instruction, and each library source
///   with a checked entry point defines that symbol once with NSPP_CONFIG_DEFINE_SYMBOL
///   at file scope: a caller built with other values fails to link, naming them.
/// ```c
/// nspp_status nspp_grid_init(nspp_grid *g, nspp_rect world, int32_t cell_px, size_t sizeof_grid);
/// #define nspp_grid_init(g, world, cell_px) nspp_grid_init((g), (world), (cell_px), NSPP_CONFIG_SIZEOF(nspp_grid))
/// /* src/grid.c */
/// NSPP_CONFIG_DEFINE_SYMBOL
/// nspp_status (nspp_grid_init)(nspp_grid *g, nspp_rect world, int32_t cell_px, size_t sizeof_grid)
/// {
///     NSPP_CONFIG_CHECK(nspp_grid, sizeof_grid);
/// ```
/// The link part needs GNU-compatible inline assembly with `.reloc ... BFD_RELOC_NONE` (GCC
/// with binutils 2.26 or later, host and arm-none-eabi); other compilers, or code built
/// with -DNSPP_NO_CONFIG_SYMBOL (no reference; the library still defines the symbol),
/// keep the size check only. (Clang's integrated assembler takes
/// the directive but drops the symbol, so under clang only the size check acts.)
#define NSPP_CONFIG_STR_(x) #x
#define NSPP_CONFIG_STR(x) NSPP_CONFIG_STR_(x)
#if defined(__GNUC__) && !defined(NSPP_NO_CONFIG_SYMBOL)
static inline size_t nspp_config_sizeof_(size_t n)
{
    /* Extended asm (the empty operand lists), not basic asm: GCC treats basic asm as a
     * barrier to the optimiser, and the code around the init call grows. */
    __asm__ __volatile__(".reloc ., BFD_RELOC_NONE, " NSPP_CONFIG_STR(NSPP_CONFIG_SYMBOL) : :);
    return n;
}
#else
static inline size_t nspp_config_sizeof_(size_t n)
{
    return n;
}
#endif
/* Weak, and guarded by .ifndef: several library sources define it, and LTO may put
 * their file-scope asm into one assembly file. Defined under NSPP_NO_CONFIG_SYMBOL too,
 * so a library built that way still serves callers that check. */
#if defined(__GNUC__)
#define NSPP_CONFIG_DEFINE_SYMBOL                                                                    \
    __asm__(".ifndef " NSPP_CONFIG_STR(NSPP_CONFIG_SYMBOL) "\n"                                     \
            ".pushsection .nspp_config,\"\",%progbits\n"                                              \
            ".weak " NSPP_CONFIG_STR(NSPP_CONFIG_SYMBOL) "\n" NSPP_CONFIG_STR(NSPP_CONFIG_SYMBOL) ":\n" \
            ".byte 0\n"                                                                              \
            ".popsection\n"                                                                          \
            ".endif");
#else
#define NSPP_CONFIG_DEFINE_SYMBOL
#endif
#define NSPP_CONFIG_SIZEOF(type) nspp_config_sizeof_(sizeof(type))
#define NSPP_CONFIG_CHECK(type, n)       \
    do {                                 \
        if ((n) != sizeof(type))         \
            return NSPP_ERR_CONFIG;      \
    } while (0)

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
