/* Fortune's sweep with exact integer predicates (see include/nspp/voronoi.h).
 *
 * Sweep line moves towards +y; sites are processed by (y, x), as ranks into a copy of
 * the distinct sites in that order (ranks become input indices again in finish()). The
 * beach line is a skip list of arcs (heights from a hash of the arc index, so
 * deterministic) over their doubly linked list, searched from a per-x-bucket hint first; circle
 * events live in a binary heap of keys with back-pointers (one event per arc, updated
 * or removed in O(log n)) that holds only the row bands the sweep has reached, later
 * events waiting unordered in one list per band (see "event queue").
 *
 * Exactness (site span <= 2^20 - 1):
 * - breakpoint order at a site event: degree-3 polynomial in 64-bit integers;
 * - three arcs converge: orientation, 64-bit;
 * - event order against sites: the circle event's sweep position y_e is irrational;
 *   its exact floor is found with exact comparisons (Q >= E^2) where the float estimate
 *   is near an integer. A site at integer y goes first when y <= floor(y_e), which is
 *   exactly the order Fortune needs (a circle event at exactly y may go either side of
 *   a site at y);
 * - two circle events: different exact floors decide, so does a whole y_e against a
 *   fractional one with the same floor, and keys farther apart than KEY_TOL; otherwise
 *   the exact sign of A + sqrt(P1) - sqrt(P2) (event_cmp_exact);
 * - coincident vertices (degree > 3): in-circle == 0, merged into one vertex.
 * Positions (vertices, clipping) are float and never decide the diagram's topology; with
 * cells the order of the points where edges meet the bounds is exact (side_cross,
 * border_locate, bpos_cmp; without cells nothing is ordered there and a clipped end takes
 * the float clip's side), and so is whether a vertex near a side lies inside the bounds
 * (vertex_place). */
#include <limits.h>
#include <math.h>
#include <stddef.h>
#include <string.h>

/* The float error bounds below (event keys, the inside margin, border positions) and the
 * NaN mark of a merged vertex (finish) hold for IEEE 754 arithmetic only. */
#if defined(__FAST_MATH__) || (defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__)
#error "src/voronoi.c needs IEEE 754 arithmetic: build it without -ffast-math / -ffinite-math-only"
#endif

#include <nspp/voronoi.h>

#include "voronoi_wide.h"

typedef nspp_vor_index vidx;

/* Kept out of line in the firmware configuration: each is called from one place, and
 * inlined into its caller it makes the Cortex-M4F code larger (make firmware). */
#if defined(__GNUC__) && !NSPP_VORONOI_WIDE
#define NSPP_VORONOI_NOINLINE __attribute__((noinline))
#else
#define NSPP_VORONOI_NOINLINE
#endif

/* Small hot helpers inlined at their few call sites: at -Os the M4F build would call them
 * (measured with make bench-fw and make firmware when they were added: arc_new, vfind,
 * edge_new and heap_place with the beach line's old tree helpers, -36 k instructions per
 * fig12b replan for +392 B). OUT_OF_LINE keeps a rarely taken path's frame away. */
#if defined(__GNUC__)
#define ALWAYS_INLINE __attribute__((always_inline)) inline
#define OUT_OF_LINE __attribute__((noinline))
#else
#define ALWAYS_INLINE inline
#define OUT_OF_LINE
#endif

/* Inlined on the host only (wide builds), where a call's register saves cost more than
 * the body: the heap's sift-down, the band lists' join and unlink, the beach line's
 * insertion and breakpoint test (-121 k instructions at n = 1 000 together, each one
 * measured out again; the M4F build keeps its calls and its flash). */
#if NSPP_VORONOI_WIDE
#define WIDE_INLINE ALWAYS_INLINE
#else
#define WIDE_INLINE
#endif

#define NONE NSPP_VORONOI_NONE
#define MAXV NSPP_VORONOI_MAX_VERTICES
#define MAXE NSPP_VORONOI_MAX_EDGES
#define MAXA (2 * NSPP_MAX_SITES)
#define SKIP_LEVELS NSPP_VORONOI_SKIP_LEVELS_
#define SKIP_TOWERS NSPP_VORONOI_SKIP_TOWERS_

/* The site position of arc x: kept in the arc in wide builds (one load less in every
 * predicate's operands), looked up in the narrow firmware build (8 B an arc of RAM). */
#if NSPP_VORONOI_WIDE
#define ARC_PT(w, A, x) ((A)[x].pt)
#else
#define ARC_PT(w, A, x) ((w)->p[(A)[x].site])
#endif

_Static_assert(NSPP_MAX_SITES <= 5000 || sizeof(vidx) == 4, "16-bit indices need NSPP_MAX_SITES <= 5000");
/* finish() writes u.x.remap while it still reads the sweep's vertex links and sites. */
_Static_assert(offsetof(nspp_voronoi, u.x.remap) + sizeof(((nspp_voronoi *)0)->u.x.remap) <=
                   offsetof(nspp_voronoi, u.s.vparent),
               "remap below the vertex links");
#if NSPP_VORONOI_VTRIPLE_
_Static_assert(offsetof(nspp_voronoi, u.x.remap) + sizeof(((nspp_voronoi *)0)->u.x.remap) <=
                   offsetof(nspp_voronoi, u.s.vtriple),
               "remap below the vertex sites");
#endif
_Static_assert(6 * (long)NSPP_MAX_SITES + 4 < (sizeof(vidx) == 2 ? 32767L : 2147483647L), "cell index range");

/* Event key, relative to the lowest site row ymin: (floor(y_e) - ymin) * 2^KEY_BITS +
 * fraction * 2^KEY_BITS (fraction within 2^-20 px, or 2^-23 from the double evaluation
 * below), or after the last site
 * (ymax - ymin + 1) * 2^KEY_BITS + the bits of the float y_e - ymax - 1 (within 1e-6
 * relative). Spans up to 2^20 - 1: KEY_BITS 24, keys < 2^44 + 2^31 (uint64). Spans up
 * to 1023 (NSPP_VORONOI_WIDE 0): KEY_BITS 21 and the float's bits halved, keys
 * < 2^31 + 2^30, one 32-bit word (one compare on the Cortex-M4F). KEY_TOL is 2^-16 px
 * either way, 16 times the fraction's error. The heap keeps keys and arcs in two arrays. */
#if NSPP_VORONOI_WIDE
typedef uint64_t hkey;
#define KEY_BITS 24
#define KEY_TOL 256
#define BAND_MIN_KSHIFT 14 /* 64 KEY_TOL */
#define KEY_FLOAT_SHIFT 0
#else
typedef uint32_t hkey;
#define KEY_BITS 21
#define KEY_TOL 32
#define BAND_MIN_KSHIFT KEY_BITS /* whole rows: parts of rows are for dense sites */
#define KEY_FLOAT_SHIFT 1
#endif
#define KEY_ONE ((hkey)1 << KEY_BITS)
/* Wide builds on 64-bit hosts key most events from one double evaluation (event_key);
 * event_floor's float estimate and exact fraction serve the rest, and every narrow or
 * 32-bit build (no double arithmetic in the firmware). */
#if NSPP_VORONOI_WIDE && UINTPTR_MAX > 0xffffffffu && !defined(NSPP_VORONOI_PORTABLE_WIDE)
#define VORONOI_DOUBLE_KEY 1
#define DKEY_MARGIN 4
#else
#define VORONOI_DOUBLE_KEY 0
#endif
typedef struct sweep {
    nspp_voronoi *vd;
    const nspp_point *p;
    int n_towers; /* skip-list towers handed out (arc_insert_after) */
    int n_arcs;
    int n_heap;
    int32_t ymin, ymax;
    hkey key_clamp;    /* (ymax - ymin + 1) * KEY_ONE: keys of events after the last site */
    float span_y; /* 2 (ymax - ymin + 1): bounds lim in event_floor */
    int small;    /* span <= SMALL_SPAN in x and y: the 64-bit predicates (see below) */
    int merged;   /* vertices merged into another (union-find links set) */
    int32_t xmin;        /* smallest site x */
    int32_t x_cells;     /* xmax - xmin + 1: the x range the hint buckets divide */
    int32_t n_hints;     /* hint buckets in use: about sqrt(n) / 2, at most NSPP_VORONOI_HINTS */
    int band;            /* events of bands <= band are in the heap, later ones wait in lists */
    int n_bands;         /* row bands of the sweep, band n_bands: events after the last site */
    int band_kshift;     /* band of an event: its key >> band_kshift (rows or parts of rows) */
    hkey band_guard;     /* parts of rows: a first event keyed from here waits for the next band */
    int n_waiting;       /* events in the band lists */
#if NSPP_VORONOI_WIDE
    int32_t bx0, by0; /* the bounds' origin: vertex positions are relative to it */
#endif
} sweep;

/* Small-span path, chosen once per build when the sites' bounding box spans at most
 * S = SMALL_SPAN = 1023 px in x and in y (every planner map). With b, c the differences
 * of two sites to a third (|components| <= S, |b|^2, |c|^2, |b - c|^2 <= 2 S^2):
 * - d = 2 cross(b, c): |d| <= 4 S^2 < 2^22;
 * - (nx, ny) = d (centre - a), q = nx^2 + ny^2 = |b|^2 |c|^2 |b - c|^2 <= 8 S^6 < 2^63,
 *   so |nx|, |ny| < 2^31.5 and q fits uint64;
 * - event floor: e = k d - ny with 0 <= k <= S + 1: e < 2^33; e >= 2^32 means e^2 > q,
 *   otherwise e^2 < 2^64 (uint64);
 * - event order: A = d1 d2 (ay1 - ay2) + d2 ny1 - d1 ny2: |A| < 2^54 + 2^54.5 < 2^56
 *   (int64); P = d^2 q < 2^107, A^2 < 2^112, B = +-(P2 - P1) - A^2: |B| < 2^113 (signed
 *   128); 4 A^2 P < 2^221 and B^2 < 2^226 (256-bit products, vw_mulcmp);
 * - in-circle: |terms| <= 2 S^2 * 2 S^2 = 2^42 (int64).
 * Larger spans (up to NSPP_VORONOI_SPAN_MAX) use the 128-bit and multiword path; both
 * paths compute the same exact signs, so the output is the same bit for bit (unit-test
 * builds assert small == wide on every exact event comparison). */
#define SMALL_SPAN 1023

/* NSPP_VORONOI_WIDE == 0 (config.h): spans above SMALL_SPAN are NSPP_ERR_RANGE and the
 * 128-bit / multiword branches below are dead code (the flag is a constant 1). */
#define SWEEP_SMALL(w) (!NSPP_VORONOI_WIDE || (w)->small)

/* A difference of two site coordinates and the products built from it. Spans up to
 * 2^20 - 1 need int64 throughout. With NSPP_VORONOI_WIDE == 0 every span is at most
 * SMALL_SPAN = 1023, so a difference, the product of two and a squared length (< 2^21)
 * fit int32, and a product of three is one 32 x 32 -> 64-bit multiply (SMULL on the
 * Cortex-M4F instead of three instructions for a 64 x 64 one). */
#if NSPP_VORONOI_WIDE
typedef int64_t sdiff;
#else
typedef int32_t sdiff;
#endif
#define SMUL(a, b) ((int64_t)(a) * (b))
/* Products of two values that fit 32 bits when NSPP_VORONOI_WIDE is 0 (every span <=
 * SMALL_SPAN; the bounds at each use): one 32 x 32 -> 64 multiply on 32-bit targets. The
 * unit tests check the bounds (proved, not tested per call otherwise). */
#if NSPP_VORONOI_WIDE
#define mul_small(a, b) ((int64_t)(a) * (int64_t)(b))
#define umul_small(a, b) ((uint64_t)(a) * (uint64_t)(b))
#elif defined(NSPP_UNIT_TESTING)
static int64_t mul_small(int64_t a, int64_t b)
{
    NSPP_ASSERT(a >= INT32_MIN && a <= INT32_MAX && b >= INT32_MIN && b <= INT32_MAX);
    return (int64_t)(int32_t)a * (int32_t)b;
}
static uint64_t umul_small(uint64_t a, uint64_t b)
{
    NSPP_ASSERT(a <= UINT32_MAX && b <= UINT32_MAX);
    return (uint64_t)(uint32_t)a * (uint32_t)b;
}
#else
#define mul_small(a, b) ((int64_t)(int32_t)(a) * (int32_t)(b))
#define umul_small(a, b) ((uint64_t)(uint32_t)(a) * (uint32_t)(b))
#endif

/* |v| < 2^40 as float with two 32-bit conversions: the high part is exact, so one
 * rounding, equal to (float)v, and no int64 conversion helper on 32-bit targets. */
static ALWAYS_INLINE float fl40(int64_t v)
{
#ifdef NSPP_UNIT_TESTING /* a proved bound (callers' comments): checked by the tests, not per call */
    NSPP_ASSERT(v > -((int64_t)1 << 40) && v < ((int64_t)1 << 40));
#endif
    return (float)(int32_t)(v >> 16) * 65536.0f + (float)(int32_t)(v & 0xffff);
}

/* int64 -> float, correctly rounded. With NSPP_VORONOI_WIDE == 0 every value converted is
 * below 2^40 (circle terms < 2^34, bounds crossings < 2^37), so no int64 conversion
 * helper (nor the soft-float adder it pulls into an image) is linked. */
static inline float fl64(int64_t v)
{
#if UINTPTR_MAX > 0xffffffffu && !defined(NSPP_VORONOI_PORTABLE_WIDE)
    return (float)v;
#elif NSPP_VORONOI_WIDE
    if (v > -((int64_t)1 << 40) && v < ((int64_t)1 << 40))
        return fl40(v);
    return (float)v;
#else
    return fl40(v);
#endif
}

/* A value below 2^31 in magnitude as float, one conversion: differences of two
 * coordinates (< 2^25: coordinates are within +-NSPP_VORONOI_COORD_LIMIT), of two sites
 * (< 2^21) and the event row limit (< 2^21). */
static inline float fl32(int64_t v)
{
    return (float)(int32_t)v;
}

/* A doubled cross product of site differences: below 2^23 when NSPP_VORONOI_WIDE is 0,
 * up to 2^43 otherwise. */
#if NSPP_VORONOI_WIDE
#define fl_cross fl64
#else
#define fl_cross fl32
#endif

/* fl64 inlined in the event computation: with NSPP_VORONOI_WIDE == 0 its values are
 * below 2^34 (|nx|, |ny| < 2^31.5, e < 2^33, d < 2^22). */
static ALWAYS_INLINE float fl64_event(int64_t v)
{
#if NSPP_VORONOI_WIDE || (UINTPTR_MAX > 0xffffffffu && !defined(NSPP_VORONOI_PORTABLE_WIDE))
    return fl64(v);
#else
    return fl40(v);
#endif
}

/* uint64 below 2^63 -> float within 2 ulp: one conversion on 64-bit hosts (-0.7 % of
 * an n = 1 000 build, make bench-voronoi), two 32-bit ones elsewhere (no int64
 * conversion helper on 32-bit targets). */
static inline float flu64(uint64_t v)
{
#if UINTPTR_MAX > 0xffffffffu && !defined(NSPP_VORONOI_PORTABLE_WIDE)
    return (float)(int64_t)v;
#else
    return (float)(uint32_t)(v >> 32) * 4294967296.0f + (float)(uint32_t)v;
#endif
}

/* ------------------------------------------------------------------ predicates */

/* cross(b - a, c - a) > 0: the breakpoints of arcs a, b, c (left to right) converge. */
static inline int converge(nspp_point a, nspp_point b, nspp_point c)
{
    const sdiff bx = (sdiff)b.x - a.x, by = (sdiff)b.y - a.y;
    const sdiff cx = (sdiff)c.x - a.x, cy = (sdiff)c.y - a.y;
    return bx * cy - by * cx > 0;
}

/* The circle through a, b, c relative to a: centre (t[0], t[1]) / t[2], t[2] = 2 cross(b -
 * a, c - a) (the event terms and the vertex position; bounds at SMALL_SPAN). */
static ALWAYS_INLINE void circle_terms(nspp_point a, nspp_point b, nspp_point c, int64_t t[3])
{
    const sdiff bx = (sdiff)b.x - a.x, by = (sdiff)b.y - a.y;
    const sdiff cx = (sdiff)c.x - a.x, cy = (sdiff)c.y - a.y;
    const sdiff b2 = bx * bx + by * by, c2 = cx * cx + cy * cy;
    t[0] = SMUL(cy, b2) - SMUL(by, c2);
    t[1] = SMUL(bx, c2) - SMUL(cx, b2);
    t[2] = 2 * (int64_t)(bx * cy - by * cx);
}

/* Sign of the in-circle determinant: > 0 when d is strictly inside the circle through
 * a, b, c taken with cross(b - a, c - a) > 0 (and < 0 outside); 0 when co-circular. */
static int incircle(int small, nspp_point a, nspp_point b, nspp_point c, nspp_point d)
{
    small = small || !NSPP_VORONOI_WIDE;
    const sdiff ax = (sdiff)a.x - d.x, ay = (sdiff)a.y - d.y;
    const sdiff bx = (sdiff)b.x - d.x, by = (sdiff)b.y - d.y;
    const sdiff cx = (sdiff)c.x - d.x, cy = (sdiff)c.y - d.y;
    if (small) {
        const int64_t v = SMUL(ax * ax + ay * ay, bx * cy - by * cx) + SMUL(bx * bx + by * by, cx * ay - cy * ax) +
                          SMUL(cx * cx + cy * cy, ax * by - ay * bx);
        return (v > 0) - (v < 0);
    }
    const vw_i128 t1 = vw_mul(ax * ax + ay * ay, bx * cy - by * cx);
    const vw_i128 t2 = vw_mul(bx * bx + by * by, cx * ay - cy * ax);
    const vw_i128 t3 = vw_mul(cx * cx + cy * cy, ax * by - ay * bx);
    return vw_sign(vw_add(vw_add(t1, t2), t3));
}

/* Site s (at sweep y = s.y) lies at or right of the breakpoint between arc a (left)
 * and arc b (right). Exact: the arcs' parabolas at x = s.x are compared through
 * |s-a|^2 (s.y-b.y) - |s-b|^2 (s.y-a.y), and the side of the parabolas' difference's
 * vertex picks which root is the breakpoint. */
static WIDE_INLINE int right_of(nspp_point s, nspp_point a, nspp_point b)
{
    const sdiff da = (sdiff)s.y - a.y, db = (sdiff)s.y - b.y;
    const sdiff ax = (sdiff)s.x - a.x, bx = (sdiff)s.x - b.x;
    if (da == 0 && db == 0) /* both on the sweep line (first row): vertical bisector */
        return 2 * (int64_t)s.x >= (int64_t)a.x + b.x;
    const int64_t g = SMUL(ax * ax + da * da, db) - SMUL(bx * bx + db * db, da);
    const sdiff h = ax * db - bx * da;
    if (db > da) /* a nearer the sweep: the breakpoint is the right root */
        return g >= 0 && h >= 0;
    if (db < da) /* b nearer: the left root */
        return g >= 0 || h < 0;
    return g >= 0; /* same y: a.x < b.x, the bisector is vertical */
}

/* ny + sqrt(q) >= m d, q = nx^2 + ny^2 <= 2^123 (small path: q64 = q < 2^63). */
static int reaches(int small, uint64_t q64, vw_i128 q, int64_t ny, int64_t d, int64_t m)
{
    small = small || !NSPP_VORONOI_WIDE;
    const int64_t md = mul_small(m, d); /* narrow: m <= S + 1, d < 2^22 */
    if (md <= ny)
        return 1;
    const uint64_t e = (uint64_t)md - (uint64_t)ny;
    if (small)
        return e < ((uint64_t)1 << 32) && q64 >= umul_small(e, e);
    if (e >= ((uint64_t)1 << 62))
        return 0;
    return vw_cmp(q, vw_mul((int64_t)e, (int64_t)e)) >= 0;
}

/* Exact floor of (ny + sqrt(nx^2 + ny^2)) / d, d > 0, or lim when it is >= lim; the
 * fraction goes to *frac (float, error < 1e-6), or when clamped f - lim (float,
 * relative error < 1e-6 of f). */
static int64_t event_floor(int small, int64_t nx, int64_t ny, int64_t d, int64_t lim, float *frac, int *whole)
{
    small = small || !NSPP_VORONOI_WIDE;
    const float fx = fl64_event(nx), fy = fl64_event(ny), fd = fl_cross(d);
    const float sq = sqrtf(fx * fx + fy * fy);
    /* No cancellation: for ny < 0, ny + sqrt(q) = nx^2 / (sqrt(q) - ny). */
    const float f = fy >= 0.0f ? (fy + sq) / fd : (fx * fx) / ((sq - fy) * fd);
    /* Beyond the last site only events compare with events: keep f - lim. */
    const float flim = fl32(lim);
    *frac = f - flim;
    *whole = 0;
    if (!(f < flim))
        return lim;
    const uint64_t ux = nx < 0 ? 0u - (uint64_t)nx : (uint64_t)nx, uy = ny < 0 ? 0u - (uint64_t)ny : (uint64_t)ny;
    const uint64_t q64 = small ? umul_small(ux, ux) + umul_small(uy, uy) : 0u; /* |nx|, |ny| < 2^31.5 */
    const vw_i128 q = small ? vw_zero() : vw_add(vw_mul(nx, nx), vw_mul(ny, ny));
    /* 0 <= f < lim <= 2^20 + 1: truncation is the floor, a 32-bit conversion (no libm
     * call, no soft-double helper on the M4F). */
    int64_t k = (int32_t)f;
    const float ff = (float)(int32_t)k;
    /* f is within 8 ulp (< 1e-6 f) of the true value: when it is that far from an
     * integer its floor is exact; otherwise decide with exact comparisons. */
    const float err = 1e-6f * f + 1e-6f;
    if (!(f - ff > err && ff + 1.0f - f > err)) {
        while (!reaches(small, q64, q, ny, d, k))
            k--;
        while (k < lim && reaches(small, q64, q, ny, d, k + 1))
            k++;
    }
#ifdef NSPP_UNIT_TESTING
    /* The unit tests check the float shortcut against the exact comparisons. */
    NSPP_ASSERT(reaches(small, q64, q, ny, d, k) && (k >= lim || !reaches(small, q64, q, ny, d, k + 1)));
    if (small && NSPP_VORONOI_WIDE) { /* and the 64-bit test against the 128-bit one */
        const vw_i128 qw = vw_add(vw_mul(nx, nx), vw_mul(ny, ny));
        NSPP_ASSERT(reaches(0, 0, qw, ny, d, k) && (k >= lim || !reaches(0, 0, qw, ny, d, k + 1)));
    }
#endif
    if (k >= lim)
        return lim;
    /* frac = (ny + sqrt(q) - k d) / d = (q - e^2) / ((sqrt(q) + e) d), e = k d - ny. */
    const int64_t e = mul_small(k, d) - ny; /* narrow: k <= S + 1, d < 2^22 */
    if (e <= 0) {
        *frac = (sq - fl64_event(e)) / fd; /* > 0: q > 0 for three distinct sites */
    } else {
        float r;
        if (small) {
            const uint64_t g = q64 - umul_small((uint64_t)e, (uint64_t)e); /* 0 < e <= sqrt(q) < 2^32 */
            *whole = g == 0; /* q == e^2 exactly: y_e is the integer k (a common tie) */
            r = flu64(g);
        } else {
            const vw_i128 g = vw_sub(q, vw_mul(e, e));
            *whole = vw_sign(g) == 0;
            r = vw_to_float(g);
        }
        *frac = r / ((sq + fl64_event(e)) * fd);
    }
    return k;
}

/* ------------------------------------------------------------------ vertices */

/* Vertex slot during the sweep: its three sites and a tag, the low 16 bits of its
 * event's exact floor (0xffff after the last site), a filter for coincidence tests. */
static void vt_set(sweep *w, int v, int a, int b, int c, uint16_t tag)
{
#if NSPP_VORONOI_VTRIPLE_
    w->vd->u.s.vtriple[v][0] = (vidx)a;
    w->vd->u.s.vtriple[v][1] = (vidx)b;
    w->vd->u.s.vtriple[v][2] = (vidx)c;
    w->vd->u.s.vtriple[v][3] = (vidx)tag;
#else
    const vidx t[4] = {(vidx)a, (vidx)b, (vidx)c, (vidx)tag};
    _Static_assert(sizeof t <= sizeof(nspp_vec), "triple and tag fit in a vertex slot");
    memcpy(&w->vd->vertices[v], t, sizeof t);
#endif
}

static void vt_get(const nspp_voronoi *vd, int v, vidx t[4])
{
#if NSPP_VORONOI_VTRIPLE_
    t[0] = vd->u.s.vtriple[v][0];
    t[1] = vd->u.s.vtriple[v][1];
    t[2] = vd->u.s.vtriple[v][2];
    t[3] = vd->u.s.vtriple[v][3];
#else
    memcpy(t, &vd->vertices[v], 4 * sizeof(vidx));
#endif
}

static ALWAYS_INLINE int vfind(nspp_voronoi *vd, int v)
{
    vidx *par = vd->u.s.vparent;
    int r = v;
    while (par[r] != r)
        r = par[r];
    while (par[v] != r) {
        const int up = par[v];
        par[v] = (vidx)r;
        v = up;
    }
    return r;
}

/* Vertex v may be at the current event's point: its tag (vt_set) is the event's, or
 * either is after the last site (different exact floors cannot coincide, and a vertex
 * merged into another has its tag). Tested before the root is looked up: few pass. */
static ALWAYS_INLINE int vertex_may_be_at(const nspp_voronoi *vd, int v, uint16_t tag)
{
#if NSPP_VORONOI_VTRIPLE_
    const uint16_t tv = (uint16_t)vd->u.s.vtriple[v][3];
#else
    vidx t[4];
    memcpy(t, &vd->vertices[v], 4 * sizeof(vidx));
    const uint16_t tv = (uint16_t)t[3];
#endif
    return tag == 0xffffu || tv == 0xffffu || tv == tag;
}

/* Vertex v coincides with the circle through its own sites and site s. */
static int vertex_on_circle(const sweep *w, int v, int s)
{
    vidx t[4];
    vt_get(w->vd, v, t);
    return incircle(SWEEP_SMALL(w), w->p[t[0]], w->p[t[1]], w->p[t[2]], w->p[s]) == 0;
}

/* ------------------------------------------------------------------ event heap */

#if !NSPP_VORONOI_WIDE /* wide builds keep each event's terms instead (event_key) */
/* Circle centre of arc x's event relative to its left site: (nx, ny) / d. */
static void event_circle(const sweep *w, int x, int64_t *nx, int64_t *ny, int64_t *d, int64_t *ay)
{
    const nspp_voronoi_arc_ *A = w->vd->u.s.arcs;
    const nspp_point a = w->p[A[A[x].prev].site];
    int64_t t[3];
    circle_terms(a, w->p[A[x].site], w->p[A[A[x].next].site], t);
    *nx = t[0];
    *ny = t[1];
    *d = t[2];
    *ay = a.y;
}
#endif

#if NSPP_VORONOI_WIDE
/* d^2 (nx^2 + ny^2) as a multiword integer. */
static vw_big event_p(const vw_big *d, int64_t nx, int64_t ny)
{
    const vw_big X = vw_big_from_i64(nx), Y = vw_big_from_i64(ny);
    vw_big q = vw_big_mul(&X, &X);
    const vw_big t = vw_big_mul(&Y, &Y);
    q = vw_big_addsub(&q, &t, 1);
    const vw_big dd = vw_big_mul(d, d);
    return vw_big_mul(&dd, &q);
}

/* Exact sign of y_e(x1) - y_e(x2), y_e = ay + (ny + sqrt(q)) / d. With
 * A = d1 d2 (ay1 - ay2) + d2 ny1 - d1 ny2, P1 = d2^2 q1, P2 = d1^2 q2 it is the sign of
 * A + sqrt(P1) - sqrt(P2) (degree 10 under the roots, 20 after squaring: < 2^430). */
/* The multiword evaluation of event_cmp_exact (portable; every platform). */
static int event_cmp_big(int64_t nx1, int64_t ny1, int64_t d1, int64_t ay1, int64_t nx2, int64_t ny2, int64_t d2,
                         int64_t ay2)
{
    /* Few live multiword values at a time (stack on the M4F). */
    vw_big A, P1, P2;
    {
        const vw_big D1 = vw_big_from_i64(d1), D2 = vw_big_from_i64(d2);
        {
            const vw_big D12 = vw_big_mul(&D1, &D2), DY = vw_big_from_i64(ay1 - ay2);
            A = vw_big_mul(&D12, &DY);
        }
        {
            const vw_big Y1 = vw_big_from_i64(ny1), Y2 = vw_big_from_i64(ny2);
            vw_big t = vw_big_mul(&D2, &Y1);
            A = vw_big_addsub(&A, &t, 1);
            t = vw_big_mul(&D1, &Y2);
            A = vw_big_addsub(&A, &t, -1);
        }
        P1 = event_p(&D2, nx1, ny1);
        P2 = event_p(&D1, nx2, ny2);
    }
    const int p12 = vw_big_cmp(&P1, &P2);
    if (A.sign == 0)
        return p12;
    if (A.sign > 0 && p12 >= 0)
        return 1;
    if (A.sign < 0 && p12 <= 0)
        return -1;
    vw_big A2 = vw_big_mul(&A, &A);
    /* A > 0: A + sqrt(P1) vs sqrt(P2): 2 A sqrt(P1) vs B = P2 - P1 - A^2.
     * A < 0: sqrt(P1) vs sqrt(P2) + |A|: C = P1 - P2 - A^2 vs 2 |A| sqrt(P2). */
    const int pos = A.sign > 0;
    vw_big B = pos ? vw_big_addsub(&P2, &P1, -1) : vw_big_addsub(&P1, &P2, -1);
    B = vw_big_addsub(&B, &A2, -1);
    if (B.sign < 0)
        return pos ? 1 : -1;
    if (B.sign == 0)
        return pos ? (P1.sign > 0 ? 1 : 0) : (P2.sign > 0 ? -1 : 0);
    A2 = vw_big_addsub(&A2, &A2, 1);
    A2 = vw_big_addsub(&A2, &A2, 1); /* 4 A^2 */
    const vw_big l = vw_big_mul(&A2, pos ? &P1 : &P2), r = vw_big_mul(&B, &B);
    return pos ? vw_big_cmp(&l, &r) : vw_big_cmp(&r, &l);
}
#endif

/* The same signs as event_cmp_big for spans <= SMALL_SPAN, in 64-, 128- and 256-bit
 * arithmetic (bounds in the comment at SMALL_SPAN). */
#if defined(__GNUC__)
__attribute__((noinline)) /* its frame stays off the multiword path's stack */
#endif
static int event_cmp_small(int64_t nx1, int64_t ny1, int64_t d1, int64_t ay1, int64_t nx2, int64_t ny2,
                           int64_t d2, int64_t ay2)
{
    const uint64_t ux1 = nx1 < 0 ? 0u - (uint64_t)nx1 : (uint64_t)nx1, uy1 = ny1 < 0 ? 0u - (uint64_t)ny1 : (uint64_t)ny1;
    const uint64_t ux2 = nx2 < 0 ? 0u - (uint64_t)nx2 : (uint64_t)nx2, uy2 = ny2 < 0 ? 0u - (uint64_t)ny2 : (uint64_t)ny2;
    if (d1 == d2) {
        /* Congruent triangles (equally spaced sites: most ties): a = d (d (ay1 - ay2) +
         * ny1 - ny2) and P1 - P2 = d^2 (q1 - q2), so their signs come from 64 bits. */
        const int64_t ad = d1 * (ay1 - ay2) + ny1 - ny2;
        const uint64_t q1 = ux1 * ux1 + uy1 * uy1, q2 = ux2 * ux2 + uy2 * uy2;
        const int q12 = (q1 > q2) - (q1 < q2);
        if (ad == 0)
            return q12;
        if (ad > 0 && q12 >= 0)
            return 1;
        if (ad < 0 && q12 <= 0)
            return -1;
    }
    const int64_t a = d1 * d2 * (ay1 - ay2) + d2 * ny1 - d1 * ny2;
    /* q < 2^63 and d^2 < 2^44 fit int64: P = d^2 q as a signed 128-bit product. */
    const vw_i128 p1 = vw_mul(d2 * d2, (int64_t)(ux1 * ux1 + uy1 * uy1));
    const vw_i128 p2 = vw_mul(d1 * d1, (int64_t)(ux2 * ux2 + uy2 * uy2));
    const int p12 = vw_cmp(p1, p2);
    if (a == 0)
        return p12;
    const int pos = a > 0;
    if (pos && p12 >= 0)
        return 1;
    if (!pos && p12 <= 0)
        return -1;
    const vw_i128 a2 = vw_mul(a, a);
    const vw_i128 b = vw_sub(pos ? vw_sub(p2, p1) : vw_sub(p1, p2), a2);
    const int bs = vw_sign(b);
    if (bs < 0)
        return pos ? 1 : -1;
    if (bs == 0)
        return pos ? (vw_sign(p1) > 0 ? 1 : 0) : (vw_sign(p2) > 0 ? -1 : 0);
    const vw_i128 a4 = vw_add(vw_add(a2, a2), vw_add(a2, a2));
    const int c = vw_mulcmp(a4, pos ? p1 : p2, b, b);
    return pos ? c : -c;
}

/* Rarely called: kept out of line so the fast comparison in ev_less stays small. */
#if defined(__GNUC__)
__attribute__((noinline))
#endif
static int event_cmp_exact(const sweep *w, int x1, int x2)
{
    int64_t nx1, ny1, d1, ay1, nx2, ny2, d2, ay2;
#if NSPP_VORONOI_WIDE
    /* The terms kept when each event was scheduled (the same as from the arcs' current
     * neighbours: every neighbour change reschedules). */
    const int64_t *t1 = w->vd->u.s.eterm[x1], *t2 = w->vd->u.s.eterm[x2];
    nx1 = t1[0], ny1 = t1[1], d1 = t1[2], ay1 = t1[3];
    nx2 = t2[0], ny2 = t2[1], d2 = t2[2], ay2 = t2[3];
#else
    event_circle(w, x1, &nx1, &ny1, &d1, &ay1);
    event_circle(w, x2, &nx2, &ny2, &d2, &ay2);
#endif
    /* Translates along x of one triple (a lattice, equally spaced corners): the same
     * circle offsets from the same row, so exactly the same y_e. */
    if (d1 == d2 && nx1 == nx2 && ny1 == ny2 && ay1 == ay2)
        return 0;
    if (SWEEP_SMALL(w)) {
        const int r = event_cmp_small(nx1, ny1, d1, ay1, nx2, ny2, d2, ay2);
#ifdef NSPP_UNIT_TESTING
#if NSPP_VORONOI_WIDE
        /* The unit tests check the small-span path against the multiword one. */
        NSPP_ASSERT(r == event_cmp_big(nx1, ny1, d1, ay1, nx2, ny2, d2, ay2));
#endif
#endif
        return r;
    }
#if NSPP_VORONOI_WIDE
    return event_cmp_big(nx1, ny1, d1, ay1, nx2, ny2, d2, ay2);
#else
    return 0; /* unreachable: spans above SMALL_SPAN were rejected */
#endif
}

#define ARC_DEAD (-2) /* arcs[].heap of an arc deleted from the beach line */

/* Key of the circle event where arc x (between its neighbours) vanishes; 0 when it has
 * none (an end of the beach line, the same site on both sides, or diverging
 * breakpoints). */
static int event_key(const sweep *w, int x, hkey *key, int keep)
{
    const nspp_voronoi_arc_ *A = w->vd->u.s.arcs;
    const int l = A[x].prev, r = A[x].next;
    if (l < 0 || r < 0)
        return 0;
    /* The same site on both sides: c == a, and cross(b - a, 0) = 0 does not converge. */
    const nspp_point a = ARC_PT(w, A, l), b = ARC_PT(w, A, x), c = ARC_PT(w, A, r);
    if (!converge(a, b, c))
        return 0;
    int64_t t[3];
    circle_terms(a, b, c, t);
    const int64_t nx = t[0], ny = t[1], d = t[2];
    const int64_t lim = (int64_t)w->ymax - a.y + 1;
    const int64_t ay = (int64_t)a.y - w->ymin;
#if NSPP_VORONOI_WIDE
    if (keep) { /* the circle for exact ties (event_cmp_exact) */
        int64_t *kept = w->vd->u.s.eterm[x];
        kept[0] = nx;
        kept[1] = ny;
        kept[2] = d;
        kept[3] = a.y;
    }
#else
    (void)keep;
#endif
#if VORONOI_DOUBLE_KEY
    {
        /* y_e - a.y = f < lim <= 2^20 + 1 within 8 roundings of 2^-53 (no cancellation,
         * as in event_floor): within 2^-29 px, 1/32 of a key unit. A fraction in key
         * units at least DKEY_MARGIN from the row's ends has the exact floor, is no whole
         * y_e, and is within 2 units of the true one. */
        const double fx = (double)nx, fy = (double)ny, fd = (double)d;
        const double sq = sqrt(fx * fx + fy * fy);
        const double f = fy >= 0.0 ? (fy + sq) / fd : (fx * fx) / ((sq - fy) * fd);
        if (f < (double)(int32_t)lim) { /* lim <= 2^20 + 1 */
            const uint64_t u = (uint64_t)(int64_t)(f * (double)KEY_ONE), fb = u & (KEY_ONE - 1); /* < 2^45 */
            if (fb >= DKEY_MARGIN && fb < KEY_ONE - DKEY_MARGIN) {
#ifdef NSPP_UNIT_TESTING
                float frac0;
                int whole0;
                NSPP_ASSERT(event_floor(SWEEP_SMALL(w), nx, ny, d, lim, &frac0, &whole0) == (int64_t)(u >> KEY_BITS) &&
                            !whole0);
#endif
                *key = (hkey)((uint64_t)ay * KEY_ONE + u);
                return 1;
            }
        }
    }
#endif
    float frac;
    int whole;
    const int64_t fl = event_floor(SWEEP_SMALL(w), nx, ny, d, lim, &frac, &whole);
    if (fl < lim) {
        /* Fraction bits 0 exactly when y_e is an integer, else 1 ... KEY_ONE - 1. */
        const float u = frac * (float)KEY_ONE;
        const hkey f = whole ? 0u : (u < 1.0f ? 1u : (u >= (float)(KEY_ONE - 1) ? KEY_ONE - 1 : (hkey)(uint32_t)u)); /* u < 2^24 */
        *key = (hkey)((uint64_t)(ay + fl) * KEY_ONE) + f;
    } else {
        /* After the last site: the bits of the float g = y_e - ymax - 1 >= 0, which
         * order like the values (IEEE 754, non-negative). */
        const float g = frac > 0.0f ? frac : 0.0f;
        uint32_t bits;
        memcpy(&bits, &g, sizeof bits);
        *key = (hkey)(w->key_clamp + (bits >> KEY_FLOAT_SHIFT));
    }
    return 1;
}

/* Event order: exact sweep position, then arc index (deterministic ties). The keys
 * decide almost always (inline); close keys and events after the last site go out of
 * line. */
static int ev_less_slow(const sweep *w, hkey ka, int a, hkey kb, int b);

static inline int ev_less(const sweep *w, hkey ka, int a, hkey kb, int b)
{
    if (ka + KEY_TOL < kb) {
        if (ka < w->key_clamp)
            return 1;
    } else if (kb + KEY_TOL < ka) {
        if (kb < w->key_clamp)
            return 0;
    }
    return ev_less_slow(w, ka, a, kb, b);
}

static int ev_less_slow(const sweep *w, hkey ka, int a, hkey kb, int b)
{
    const hkey clamp = w->key_clamp;
    int c;
    if (ka < clamp && kb < clamp) {
        /* The floors are exact: different floors decide; so does a whole y_e (fraction
         * bits 0) against the same floor; otherwise the keys within tolerance. */
        const hkey fa = ka >> KEY_BITS, fb = kb >> KEY_BITS;
        if (fa != fb || (ka & (KEY_ONE - 1)) == 0 || (kb & (KEY_ONE - 1)) == 0)
            c = (ka > kb) - (ka < kb);
        else if (ka + KEY_TOL < kb)
            c = -1;
        else if (kb + KEY_TOL < ka)
            c = 1;
        else
            c = event_cmp_exact(w, a, b);
#ifdef NSPP_UNIT_TESTING
        /* The unit tests check the key rules against the exact order (for two events
         * whose arcs still have the neighbours their keys were computed with). */
        hkey fa2, fb2;
        if (event_key(w, a, &fa2, 0) && fa2 == ka && event_key(w, b, &fb2, 0) && fb2 == kb)
            NSPP_ASSERT(c == event_cmp_exact(w, a, b));
#endif
    } else if (ka < clamp || kb < clamp) {
        c = ka < kb ? -1 : 1; /* one before ymax + 1, the other at or after it */
    } else {
        /* Both after the last site: relative float error. */
        const uint32_t ba = (uint32_t)(ka - clamp) << KEY_FLOAT_SHIFT, bb = (uint32_t)(kb - clamp) << KEY_FLOAT_SHIFT;
        float ga, gb;
        memcpy(&ga, &ba, sizeof ga);
        memcpy(&gb, &bb, sizeof gb);
        const float tol = 1e-6f * (ga + gb + w->span_y) + 1.0f / 64.0f;
        if (ga + tol < gb)
            return 1;
        if (gb + tol < ga)
            return 0;
        c = event_cmp_exact(w, a, b);
    }
    return c < 0 || (c == 0 && a < b);
}

static ALWAYS_INLINE void heap_place(sweep *w, int pos, hkey k, int arc)
{
    w->vd->u.s.hkey[pos] = k;
    w->vd->u.s.harc[pos] = (vidx)arc;
    w->vd->u.s.arcs[arc].heap = (vidx)pos;
}

static inline void heap_up(sweep *w, int pos)
{
    const hkey *hk = w->vd->u.s.hkey;
    const vidx *ha = w->vd->u.s.harc;
    const hkey k = hk[pos];
    const int x = ha[pos];
    while (pos > 0) {
        const int up = (pos - 1) / 2;
        if (!ev_less(w, k, x, hk[up], ha[up]))
            break;
        heap_place(w, pos, hk[up], ha[up]);
        pos = up;
    }
    heap_place(w, pos, k, x);
}

static WIDE_INLINE void heap_down(sweep *w, int pos)
{
    const hkey *hk = w->vd->u.s.hkey;
    const vidx *ha = w->vd->u.s.harc;
    const hkey k = hk[pos];
    const int x = ha[pos], n = w->n_heap; /* a local: heap_place's stores may alias it */
    for (;;) {
        int c = 2 * pos + 1;
        if (c >= n)
            break;
        if (c + 1 < n && ev_less(w, hk[c + 1], ha[c + 1], hk[c], ha[c]))
            c++;
        if (!ev_less(w, hk[c], ha[c], k, x))
            break;
        heap_place(w, pos, hk[c], ha[c]);
        pos = c;
    }
    heap_place(w, pos, k, x);
}

static void event_remove(sweep *w, int arc)
{
    nspp_voronoi_arc_ *A = w->vd->u.s.arcs;
    const int pos = A[arc].heap;
    if (pos < 0)
        return;
    A[arc].heap = NONE;
    w->n_heap--;
    if (pos == w->n_heap)
        return;
    /* Floyd: walk the hole down to a leaf (one comparison per level), put the last
     * entry there and sift it up. */
    const hkey *hk = w->vd->u.s.hkey;
    const vidx *ha = w->vd->u.s.harc;
    const hkey mk = hk[w->n_heap];
    const int mx = ha[w->n_heap];
    int hole = pos;
    for (;;) {
        int c = 2 * hole + 1;
        if (c >= w->n_heap)
            break;
        if (c + 1 < w->n_heap && ev_less(w, hk[c + 1], ha[c + 1], hk[c], ha[c]))
            c++;
        heap_place(w, hole, hk[c], ha[c]);
        hole = c;
    }
    heap_place(w, hole, mk, mx);
    heap_up(w, hole);
}

/* The heap's first event goes (the circle event being processed): the last entry
 * takes its place and sifts down. Its arc's heap field is left to the caller, which
 * deletes the arc (arc_delete marks it dead). */
static void heap_pop(sweep *w)
{
    nspp_voronoi *vd = w->vd;
    const int n = --w->n_heap;
    if (n > 0) {
        vd->u.s.hkey[0] = vd->u.s.hkey[n];
        vd->u.s.harc[0] = vd->u.s.harc[n];
        heap_down(w, 0);
    }
}

/* ------------------------------------------------------------------ event queue */

/* The heap holds only the events of the row bands up to w->band; each later band keeps
 * its events in an unordered list (up to 2 n + 1 bands over the sites' rows, or parts of
 * rows, a few events each), joining the heap when the sweep reaches the band. Most events are
 * scheduled and cancelled while they wait: O(1) each, no comparison. Row bands follow
 * the exact floors of the keys, so every event of a later band is after every event in
 * the heap and the heap's first is the first of all, as with one heap over everything
 * (parts of rows: see band_set); the heap keeps the worst case at O(log n) per event.
 *
 * arcs[].heap of an arc whose event waits in band b's list: ARC_WAITING - b (<= -3). */
#define ARC_WAITING (-3)

static inline int event_band(const sweep *w, hkey key)
{
    return key >= w->key_clamp ? w->n_bands : (int)(key >> w->band_kshift); /* < n_bands <= 2 n + 1 */
}

static WIDE_INLINE void band_unlink(sweep *w, int x)
{
    nspp_voronoi *vd = w->vd;
    const int pv = vd->u.s.bprev[x], nx = vd->u.s.bnext[x];
    if (pv >= 0)
        vd->u.s.bnext[pv] = (vidx)nx;
    else
        vd->u.s.bhead[ARC_WAITING - vd->u.s.arcs[x].heap] = (vidx)nx;
    if (nx >= 0)
        vd->u.s.bprev[nx] = (vidx)pv;
    vd->u.s.arcs[x].heap = NONE;
    w->n_waiting--;
}

static void heap_add(sweep *w, int x, hkey key)
{
    const int at = w->n_heap++;
    w->vd->u.s.hkey[at] = key;
    w->vd->u.s.harc[at] = (vidx)x;
    heap_up(w, at);
}

/* Schedule arc x's event (it has none queued) of band b. */
static void event_add(sweep *w, int x, hkey key, int b)
{
    if (b <= w->band) {
        heap_add(w, x, key);
        return;
    }
    nspp_voronoi *vd = w->vd;
    const int h = vd->u.s.bhead[b];
    vd->u.s.akey[x] = key;
    vd->u.s.bprev[x] = NONE;
    vd->u.s.bnext[x] = (vidx)h;
    if (h >= 0)
        vd->u.s.bprev[h] = (vidx)x;
    vd->u.s.bhead[b] = (vidx)x;
    vd->u.s.arcs[x].heap = (vidx)(ARC_WAITING - b);
    w->n_waiting++;
}

#ifdef NSPP_UNIT_TESTING
/* Nonzero: whole-row bands only, for the tests to check that parts of rows change
 * nothing in the output. */
int nspp_voronoi_test_whole_rows;
#define WHOLE_ROWS_ONLY (nspp_voronoi_test_whole_rows != 0)
#else
#define WHOLE_ROWS_ONLY 0
#endif

/* Set w->band to b. With parts of rows, a band's edge may split keys closer than
 * KEY_TOL, whose order only the exact test knows: the heap's first goes once its key is
 * below the next band's start by more than that, else the next band joins first. */
static void band_set(sweep *w, int b)
{
    w->band = b;
    w->band_guard = BAND_MIN_KSHIFT < KEY_BITS && w->band_kshift < KEY_BITS && b < w->n_bands
                        ? (hkey)(((hkey)(b + 1) << w->band_kshift) - KEY_TOL)
                        : (hkey)~(hkey)0;
}

/* The next band's events join the heap (the sweep reaches that band). */
static WIDE_INLINE void band_join(sweep *w)
{
    nspp_voronoi *vd = w->vd;
    const int b = w->band + 1;
    band_set(w, b);
    for (int x = vd->u.s.bhead[b]; x >= 0;) {
        const int nx = vd->u.s.bnext[x];
        heap_add(w, x, vd->u.s.akey[x]);
        w->n_waiting--;
        x = nx;
    }
    vd->u.s.bhead[b] = NONE;
}

/* Arc x's event, if any (pos: its arcs[].heap), is cancelled. */
static void event_cancel(sweep *w, int x, int pos)
{
    if (pos >= 0)
        event_remove(w, x);
    else if (pos <= ARC_WAITING)
        band_unlink(w, x);
}

#if NSPP_VORONOI_WIDE && defined(__GNUC__)
/* Out of line on the host: event_update stays smaller (-14 k at n = 1 000). */
static __attribute__((noinline)) void event_cancel_call(sweep *w, int x)
{
    event_cancel(w, x, w->vd->u.s.arcs[x].heap);
}
#endif

/* (Re)schedule the circle event where arc x (between its neighbours) vanishes, if
 * any: a heap entry is updated in place, a waiting one re-keyed in its band or moved,
 * or the event added or cancelled. */
static void event_update(sweep *w, int x)
{
    nspp_voronoi_arc_ *A = w->vd->u.s.arcs;
    hkey key;
#if NSPP_VORONOI_WIDE && defined(__GNUC__)
    if (!event_key(w, x, &key, 1)) {
        if (A[x].heap != NONE)
            event_cancel_call(w, x);
        return;
    }
    const int pos = A[x].heap;
#else
    const int pos = A[x].heap;
    if (!event_key(w, x, &key, 1)) {
        event_cancel(w, x, pos);
        return;
    }
#endif
    const int b = event_band(w, key);
    if (pos <= ARC_WAITING) {
        if (b == ARC_WAITING - pos) {
            w->vd->u.s.akey[x] = key; /* same band: the list has no order */
            return;
        }
        band_unlink(w, x);
    } else if (pos >= 0) {
        if (b <= w->band) {
            /* The order is exact (not only the key): try up, then down. */
            w->vd->u.s.hkey[pos] = key;
            heap_up(w, pos);
            if (A[x].heap == pos)
                heap_down(w, pos);
            return;
        }
        event_remove(w, x);
    }
    event_add(w, x, key, b);
}

/* ------------------------------------------------------------------ beach line (skip list) */

#ifdef NSPP_UNIT_TESTING
/* Test hooks: no hints (every site searched down the skip list), a height limit for
 * the arcs after the head (> 0), a smaller tower pool (> 0: that many, the head's
 * included), and the steps searches took. */
int nspp_voronoi_test_no_hints, nspp_voronoi_test_max_height, nspp_voronoi_test_towers;
long nspp_voronoi_test_find_steps;
#define TEST_NO_HINTS (nspp_voronoi_test_no_hints != 0)
#define TEST_MAX_HEIGHT(h) (nspp_voronoi_test_max_height > 0 && (h) > nspp_voronoi_test_max_height ? nspp_voronoi_test_max_height : (h))
#define TOWERS_FULL(w) ((w)->n_towers >= (nspp_voronoi_test_towers > 0 ? nspp_voronoi_test_towers : SKIP_TOWERS))
#define FIND_STEP() (nspp_voronoi_test_find_steps++)
#else
#define TEST_NO_HINTS 0
#define TEST_MAX_HEIGHT(h) (h)
#define TOWERS_FULL(w) ((w)->n_towers >= SKIP_TOWERS)
#define FIND_STEP() ((void)0)
#endif

/* Level 1 is the prev/next list of the arcs. An arc of height >= 2 (1 in 8, from a hash
 * of its index: no storage, deterministic) is also in level 2 (prev2/next2), and one of
 * height >= 3 in levels 3 ... its height through its tower (u.s.tprev/tnext/theight).
 * Arc 0, the first row's first, is the head of every level: it stays leftmost (nothing is
 * inserted before it and an end of the beach line never vanishes). Towers are handed out
 * in arc order, one in 64 arcs expected, SKIP_TOWERS of them (twice that); once they are
 * gone a new arc stops at level 2 (searches get slower, never wrong). Insertion and
 * deletion are O(1) expected, a search O(log n). */
#define SKIP_NOT_IN ((vidx)-2) /* next2 of an arc of height 1 */

static ALWAYS_INLINE int arc_height(int x)
{
    uint32_t h = (uint32_t)x * 0x9E3779B1u; /* Fibonacci hashing: the top bits, 3 a level */
    int k = 1;
    while (h >= 0xE0000000u && k < SKIP_LEVELS) {
        k++;
        h <<= 3;
    }
    return k;
}

static ALWAYS_INLINE int arc_new(sweep *w, int site)
{
    if (w->n_arcs >= MAXA)
        return -1;
    const int x = w->n_arcs++;
    nspp_voronoi_arc_ *a = &w->vd->u.s.arcs[x];
    const nspp_voronoi_arc_ fresh = {.site = (vidx)site, .prev = NONE, .next = NONE, .prev2 = NONE,
                                     .next2 = SKIP_NOT_IN, .tower = NONE, .bp = NONE, .heap = NONE,
#if NSPP_VORONOI_WIDE
                                     .pt = w->p[site]
#endif
    };
    *a = fresh;
    return x;
}

/* Tower t's neighbours at level k >= 3. */
#define TPREV(vd, t, k) ((vd)->u.s.tprev[t][(k) - 3])
#define TNEXT(vd, t, k) ((vd)->u.s.tnext[t][(k) - 3])

/* Every level is a doubly linked list of arcs: NEXT(i) and PREV(i) name arc i's links at
 * that level (L1*, L2* and LK* below). Link x after p, and unlink x (never the head, so
 * it has a predecessor). */
#define DL_INSERT_AFTER(NEXT, PREV, p, x)                                                      \
    do {                                                                                       \
        const int n_ = NEXT(p);                                                                \
        PREV(x) = (vidx)(p);                                                                   \
        NEXT(x) = (vidx)n_;                                                                    \
        NEXT(p) = (vidx)(x);                                                                   \
        if (n_ >= 0)                                                                           \
            PREV(n_) = (vidx)(x);                                                              \
    } while (0)
#define DL_UNLINK(NEXT, PREV, x)                                                               \
    do {                                                                                       \
        const int p_ = PREV(x), n_ = NEXT(x);                                                  \
        NEXT(p_) = (vidx)n_;                                                                   \
        if (n_ >= 0)                                                                           \
            PREV(n_) = (vidx)p_;                                                               \
    } while (0)
#define L1NEXT(i) A[i].next
#define L1PREV(i) A[i].prev
#define L2NEXT(i) A[i].next2
#define L2PREV(i) A[i].prev2
#define LKNEXT(i) TNEXT(vd, A[i].tower, k)
#define LKPREV(i) TPREV(vd, A[i].tower, k)

/* Insert arc x right after arc at (at < 0: x is arc 0, the head). */
static WIDE_INLINE void arc_insert_after(sweep *w, int at, int x)
{
    nspp_voronoi *vd = w->vd;
    nspp_voronoi_arc_ *A = vd->u.s.arcs;
    if (at < 0) { /* the head: every level, all empty */
        A[x].next2 = NONE;
        A[x].tower = 0;
        vd->u.s.theight[0] = SKIP_LEVELS;
        memset(vd->u.s.tnext[0], 0xff, sizeof vd->u.s.tnext[0]); /* NONE (its prev links are never read) */
        w->n_towers = 1;
        return;
    }
    DL_INSERT_AFTER(L1NEXT, L1PREV, at, x);
    const int h = TEST_MAX_HEIGHT(arc_height(x));
    if (h < 2)
        return;
    int p = at; /* x's predecessor at each level in turn: back along the level below */
    while (A[p].next2 == SKIP_NOT_IN)
        p = A[p].prev;
    DL_INSERT_AFTER(L2NEXT, L2PREV, p, x);
    if (h < 3 || TOWERS_FULL(w))
        return;
    const int t = w->n_towers++;
    A[x].tower = (vidx)t;
    vd->u.s.theight[t] = (vidx)h;
    for (int k = 3; k <= h; k++) {
        while (A[p].tower == NONE || vd->u.s.theight[A[p].tower] < k)
            p = k == 3 ? A[p].prev2 : TPREV(vd, A[p].tower, k - 1);
        /* DL_INSERT_AFTER with x's tower t at hand (LKNEXT would read it again: +12 B on
         * the M4F). */
        const int tp = A[p].tower, nk = TNEXT(vd, tp, k);
        TPREV(vd, t, k) = (vidx)p;
        TNEXT(vd, t, k) = (vidx)nk;
        TNEXT(vd, tp, k) = (vidx)x;
        if (nk >= 0)
            TPREV(vd, A[nk].tower, k) = (vidx)x;
    }
}

/* Arc x leaves the beach line (never the head: an end of the beach line never vanishes). */
static void arc_delete(sweep *w, int x)
{
    nspp_voronoi *vd = w->vd;
    nspp_voronoi_arc_ *A = vd->u.s.arcs;
    DL_UNLINK(L1NEXT, L1PREV, x);
    A[x].heap = ARC_DEAD; /* off the beach line: a stale hint (arc_find) */
    if (A[x].next2 == SKIP_NOT_IN)
        return;
    DL_UNLINK(L2NEXT, L2PREV, x);
    const int t = A[x].tower;
    if (t == NONE)
        return;
    for (int k = 3; k <= vd->u.s.theight[t]; k++)
        DL_UNLINK(LKNEXT, LKPREV, x);
}

/* Arc directly above site s: the first arc whose right breakpoint lies right of s
 * (a lower bound; "s left of the breakpoint" is monotone along the beach line). First
 * from the hint of s's x bucket (the arc of the last site there, or when that has left
 * the beach line the neighbour it left, usually within a step or two of s on uniform
 * input), at most HINT_STEPS exact predicates along the list; otherwise down the skip
 * list, a few exact predicates per level. The same arc either way. */
#define HINT_STEPS 6
static int skip_find(const sweep *w, nspp_point s);
static int arc_find(const sweep *w, nspp_point s, int h)
{
    const nspp_voronoi_arc_ *A = w->vd->u.s.arcs;
    /* A hint that has left the beach line: its left neighbour when it left (arcs are
     * never reused, so its links still say), which may have left since, and so on. */
    for (int k = 0; h >= 0 && A[h].heap == ARC_DEAD; k++)
        h = k < HINT_STEPS ? A[h].prev : NONE;
    if (h >= 0 && !TEST_NO_HINTS) {
        int nx = A[h].next;
        if (nx >= 0 && right_of(s, ARC_PT(w, A, h), ARC_PT(w, A, nx))) {
            for (int k = 0; k < HINT_STEPS; k++) { /* s is right of h: walk right */
                h = nx;
                nx = A[h].next;
                if (nx < 0 || !right_of(s, ARC_PT(w, A, h), ARC_PT(w, A, nx)))
                    return h;
            }
        } else {
            for (int k = 0; k < HINT_STEPS; k++) { /* s is left of h's right end: walk left */
                const int pv = A[h].prev;
                if (pv < 0 || right_of(s, ARC_PT(w, A, pv), ARC_PT(w, A, h)))
                    return h;
                h = pv;
            }
        }
    }
    return skip_find(w, s);
}

/* Down the skip list from the head; every arc before x has s right of its right
 * breakpoint, so x moves on to y when the arc before y has. */
static OUT_OF_LINE int skip_find(const sweep *w, nspp_point s)
{
    const nspp_voronoi *vd = w->vd;
    const nspp_voronoi_arc_ *A = vd->u.s.arcs;
    int x = 0;
    for (int k = SKIP_LEVELS; k >= 1; k--) {
        for (;;) {
            const int y = k == 1 ? A[x].next : k == 2 ? A[x].next2 : TNEXT(vd, A[x].tower, k);
            FIND_STEP();
            if (y < 0 || !right_of(s, ARC_PT(w, A, A[y].prev), ARC_PT(w, A, y)))
                break;
            x = y;
        }
    }
    return x;
}

/* ------------------------------------------------------------------ edges */

static ALWAYS_INLINE int edge_new(sweep *w, int sl, int sr, int v0)
{
    nspp_voronoi *vd = w->vd;
    if (vd->n_edges >= MAXE)
        return -1;
    const int e = vd->n_edges++;
    vd->edges[e].site[0] = (vidx)sl;
    vd->edges[e].site[1] = (vidx)sr;
    vd->edges[e].vertex[0] = (vidx)v0;
    vd->edges[e].vertex[1] = NONE;
    return e;
}

NSPP_VORONOI_NOINLINE static nspp_status site_event(sweep *w, int s)
{
    nspp_voronoi_arc_ *A = w->vd->u.s.arcs;
    /* x - xmin < 2^21 and n_hints <= 512: the product fits int32 (no 64-bit division). */
    vidx *hint = &w->vd->u.s.hint[(w->p[s].x - w->xmin) * w->n_hints / w->x_cells];
    const int x = arc_find(w, w->p[s], *hint);
    const int b = A[x].site;
    const int e = edge_new(w, b, s, NONE);
    const int xs = arc_new(w, s);
    const int xb = arc_new(w, b);
    if (e < 0 || xs < 0 || xb < 0)
        return NSPP_ERR_CAPACITY;
    A[xs].bp = (vidx)(2 * e + 1); /* breakpoint (b, s) moves along +d(b, s): end 1 */
    A[xb].bp = (vidx)(2 * e);     /* breakpoint (s, b): end 0 */
    arc_insert_after(w, x, xs);
    arc_insert_after(w, xs, xb);
    *hint = (vidx)xs;
    event_update(w, x);
    event_update(w, xb);
    return NSPP_OK;
}

NSPP_VORONOI_NOINLINE static nspp_status circle_event(sweep *w)
{
    const int x = w->vd->u.s.harc[0];
    nspp_voronoi *vd = w->vd;
    nspp_voronoi_arc_ *A = vd->u.s.arcs;
    const int la = A[x].prev, rc = A[x].next;
    const int a = A[la].site, b = A[x].site, c = A[rc].site;
    const unsigned h1 = (unsigned)A[x].bp, h2 = (unsigned)A[rc].bp; /* breakpoints: 2 edge + end */
    nspp_voronoi_edge *e1 = &vd->edges[h1 >> 1], *e2 = &vd->edges[h2 >> 1];
    const int o1 = e1->vertex[1 - (h1 & 1)], o2 = e2->vertex[1 - (h2 & 1)];
    int v = NONE;
    const hkey key = vd->u.s.hkey[0];
#ifdef NSPP_UNIT_TESTING
    NSPP_ASSERT(event_band(w, key) <= w->band); /* popped from a band the sweep has reached */
#endif
    const uint16_t tag =
        key >= w->key_clamp ? (uint16_t)0xffffu : (uint16_t)((uint64_t)((int64_t)(key >> KEY_BITS) + w->ymin) & 0xfffeu);
    /* Degree > 3: an edge whose other end is already this point has zero length. */
    if (o1 >= 0 && vertex_may_be_at(vd, o1, tag)) {
        const int r1 = vfind(vd, o1);
        if (vertex_on_circle(w, r1, c)) {
            v = r1;
            e1->site[0] = NONE;
        }
    }
    if (o2 >= 0 && vertex_may_be_at(vd, o2, tag)) {
        const int r2 = vfind(vd, o2);
        if (vertex_on_circle(w, r2, a)) {
            if (v >= 0 && v != r2) {
                vd->u.s.vparent[r2] = (vidx)v;
#if NSPP_VORONOI_WIDE
                vd->vertices[r2].x = NAN; /* finish(): not clearly inside, so looked at */
#endif
                w->merged++;
            } else
                v = r2;
            e2->site[0] = NONE;
        }
    }
    if (v < 0) {
        if (vd->n_vertices >= MAXV)
            return NSPP_ERR_CAPACITY;
        v = vd->n_vertices++;
        vd->u.s.vparent[v] = (vidx)v;
        vt_set(w, v, a, b, c, tag);
#if NSPP_VORONOI_WIDE
        /* Its position from the event's kept circle, as finish() would from its sites. */
        const int64_t *t = vd->u.s.eterm[x];
        const float d = fl_cross(t[2]);
        const nspp_point pa = ARC_PT(w, A, la);
        vd->vertices[v].x = fl32((int64_t)pa.x - w->bx0) + fl64(t[0]) / d;
        vd->vertices[v].y = fl32((int64_t)pa.y - w->by0) + fl64(t[1]) / d;
#endif
    }
    e1->vertex[h1 & 1] = (vidx)v;
    e2->vertex[h2 & 1] = (vidx)v;
    const int e = edge_new(w, a, c, v);
    if (e < 0)
        return NSPP_ERR_CAPACITY;
    A[rc].bp = (vidx)(2 * e + 1);
    heap_pop(w);
    arc_delete(w, x);
    event_update(w, la);
    event_update(w, rc);
    return NSPP_OK;
}

/* ------------------------------------------------------------------ sorting */

/* Sort key: 40 bits for spans up to 2^20 - 1, 20 bits when they are at most 1023. */
#if NSPP_VORONOI_WIDE
typedef uint64_t skey;
#else
typedef uint32_t skey;
#endif

/* Sites by (y, x, index): stable LSD radix sort, 8-bit digits, on the key
 * (y - ymin) 2^b + (x - xmin), 2^b > xmax - xmin (both below 2^20, checked by the
 * caller; a narrow key needs fewer passes: 3 for an 880 px map instead of 4). */
static void sort_sites(nspp_voronoi *vd, int n, const nspp_point *p, int32_t xmin, int32_t xmax, int32_t ymin,
                       int32_t ymax)
{
    int b = 0, by = 0;
    while (b < 20 && ((int64_t)xmax - xmin) >> b != 0)
        b++;
    while (by < 20 && ((int64_t)ymax - ymin) >> by != 0)
        by++;
    const int passes = (b + by + 7) / 8; /* the digits of the largest key */
    /* The last pass reads key2 and writes the sweep's order array, which overlays key. */
    skey *key = passes & 1 ? vd->u.r.key2 : vd->u.r.key, *key2 = passes & 1 ? vd->u.r.key : vd->u.r.key2;
    vidx *o = vd->u.r.idx, *o2 = vd->u.r.idx2;
    vidx *const order = vd->u.s.order;
    vidx count[257] = {0}; /* counts <= n <= NSPP_MAX_SITES fit the index type */
    for (int i = 0; i < n; i++) { /* the keys, and the first digit's counts */
        const skey k = (skey)(((skey)((int64_t)p[i].y - ymin) << b) | (skey)((int64_t)p[i].x - xmin));
        key[i] = k;
        o[i] = (vidx)i;
        count[(k & 0xffu) + 1]++;
    }
    if (passes == 0) /* one position */
        for (int i = 0; i < n; i++)
            order[i] = (vidx)i;
    for (int shift = 0; shift < 8 * passes; shift += 8) {
        if (shift > 0) {
            memset(count, 0, sizeof count);
            for (int i = 0; i < n; i++)
                count[((key[i] >> shift) & 0xffu) + 1]++;
        }
        for (int d = 0; d < 256; d++)
            count[d + 1] = (vidx)(count[d + 1] + count[d]);
        if (shift == 8 * passes - 8) {
            for (int i = 0; i < n; i++)
                order[count[(key[i] >> shift) & 0xffu]++] = o[i];
        } else {
            for (int i = 0; i < n; i++) {
                const int at = count[(key[i] >> shift) & 0xffu]++;
                key2[at] = key[i];
                o2[at] = o[i];
            }
        }
        skey *tk = key;
        key = key2;
        key2 = tk;
        vidx *to = o;
        o = o2;
        o2 = to;
    }
}

/* ------------------------------------------------------------------ clipping */

typedef struct clipctx {
    float x0, y0, x1, y1;
} clipctx;

static int border_side(const clipctx *b, float x, float y)
{
    if (y == b->y0 && x < b->x1)
        return 0;
    if (x == b->x1 && y < b->y1)
        return 1;
    if (y == b->y1 && x > b->x0)
        return 2;
    return 3;
}

/* Exact position where the bisector of sites a, b meets the line of side k
 * (0: y = y0, 1: x = x1, 2: y = y1, 3: x = x0): the coordinate along the side is
 * base + num / den with den > 0 (den == 0: the bisector is parallel to the side).
 * From 2 (P - A).u = |u|^2, u = B - A: |u| components <= 2^20 (span), a bounds
 * coordinate minus a site coordinate < 2^32, so |num| <= 2^41 + 2^53 < 2^54 and
 * 0 <= den <= 2^21 (int64). Float positions never order border points: at 2^22 two
 * crossings 1/4 px apart round to one float (tests/data/fuzz_voronoi_border_tie.bin). */
typedef struct bpos {
    int64_t base, num, den;
} bpos;

static bpos side_cross(const nspp_point *p, nspp_rect r, int side, int a, int b)
{
    const nspp_point A = p[a], B = p[b];
    const int64_t ux = (int64_t)B.x - A.x, uy = (int64_t)B.y - A.y, u2 = ux * ux + uy * uy;
    bpos o;
    if (side & 1) {
        const int64_t X = side == 1 ? r.x1 : r.x0;
        o.base = A.y;
        o.num = u2 - 2 * (X - A.x) * ux;
        o.den = 2 * uy;
    } else {
        const int64_t Y = side == 0 ? r.y0 : r.y1;
        o.base = A.x;
        o.num = u2 - 2 * (Y - A.y) * uy;
        o.den = 2 * ux;
    }
    if (o.den < 0) {
        o.num = -o.num;
        o.den = -o.den;
    }
    return o;
}

#if NSPP_VORONOI_CELLS /* the border order closes cells only */
/* Sign of (base + num / den) - c, c an integer bounds coordinate: |c - base| den < 2^53. */
static int bpos_cmp_int(bpos o, int64_t c)
{
    const int64_t t = o.num - (c - o.base) * o.den;
    return (t > 0) - (t < 0);
}

/* Sign of u - v: (bu - bv) du dv + nu dv - nv du, |bu - bv| <= 2^20 (two sites) so the
 * first term is < 2^62, the others < 2^75 (128-bit). */
static int bpos_cmp(bpos u, bpos v)
{
#if !NSPP_VORONOI_WIDE
    /* Spans <= 1023: |bu - bv| < 2^10, den <= 2^11, |num| < 2^37 (a bounds coordinate
     * minus a site coordinate < 2^25): every term below 2^48. */
    const int64_t s = (u.base - v.base) * u.den * v.den + u.num * v.den - v.num * u.den;
    return (s > 0) - (s < 0);
#endif
    const vw_i128 t = vw_add(vw_mul((u.base - v.base) * u.den, v.den), vw_sub(vw_mul(u.num, v.den), vw_mul(v.num, u.den)));
    return vw_sign(t);
}

/* Coordinate where side k starts along it (its start corner belongs to it); side k
 * ends where side k + 2 starts. Sides 0, 1 run towards +x, +y; sides 2, 3 back. */
static inline int64_t side_start(nspp_rect r, int k)
{
    return k == 0 ? r.x0 : (k == 1 ? r.y0 : (k == 2 ? r.x1 : r.y1));
}

/* The side the crossing of bisector (a, b) near side k (float clipping) really lies on,
 * exactly; *corner when it is that side's start corner. */
static int border_locate(const nspp_point *p, nspp_rect r, int side, int a, int b, int *corner)
{
    *corner = 0;
    for (int it = 0; it < 4; it++) {
        const bpos o = side_cross(p, r, side, a, b);
        if (o.den == 0)
            break;
        const int g = side < 2 ? 1 : -1;
        const int cs = g * bpos_cmp_int(o, side_start(r, side));
        if (cs < 0) {
            side = (side + 3) & 3;
            continue;
        }
        if (g * bpos_cmp_int(o, side_start(r, (side + 2) & 3)) >= 0) {
            side = (side + 1) & 3;
            continue;
        }
        *corner = cs == 0;
        break;
    }
    return side;
}

/* Perimeter order key along a side (increasing counter-clockwise in a y-up frame);
 * only a fallback for a bisector parallel to its side (never after border_locate). */
static inline float side_pos(int side, float x, float y)
{
    switch (side) {
    case 0: return x;
    case 1: return y;
    case 2: return -x;
    default: return -y;
    }
}

/* Counter-clockwise order of border points, exact (then by vertex index). Positions
 * along a side farther apart than tol decide in float: every border position is within
 * 10 2^-24 (w + h) of its true value (a vertex: site offset plus centre offset, each
 * below w + h, three roundings; a crossing: base plus num / den, two), so tol =
 * 2^-16 (w + h) leaves a margin of 6; closer ones use the exact crossings. */
static OUT_OF_LINE int border_tie(const nspp_point *p, nspp_rect r, const nspp_voronoi_border_ *a,
                                   const nspp_voronoi_border_ *b, float pa, float pb)
{
    const bpos u = side_cross(p, r, a->side, a->after, a->before), v = side_cross(p, r, b->side, b->after, b->before);
    int c;
    if (u.den == 0 || v.den == 0) {
        c = (pa > pb) - (pa < pb);
    } else {
        c = bpos_cmp(u, v);
        if (a->side >= 2)
            c = -c;
    }
    if (c != 0)
        return c < 0;
    return a->vertex < b->vertex;
}

/* Inline: the sides and the float positions decide almost every comparison of the sort. */
static ALWAYS_INLINE int border_less(const nspp_point *p, nspp_rect r, float tol, const nspp_voronoi_border_ *a,
                                     const nspp_voronoi_border_ *b)
{
    if (a->side != b->side)
        return a->side < b->side;
    const float pa = side_pos(a->side, a->x, a->y), pb = side_pos(b->side, b->x, b->y);
    if (pa + tol < pb)
        return 1;
    if (pb + tol < pa)
        return 0;
    return border_tie(p, r, a, b, pa, pb);
}

#endif

/* Position of the point where bisector (sl, sr) meets side `side`, from the exact crossing
 * (base + num / den, two roundings), clamped to the side (its start corner when
 * `corner`; a bisector parallel to the side keeps (x, y)). */
static void border_pos(const clipctx *bc, const nspp_point *p, nspp_rect r, int side, int sl, int sr, int corner,
                       float *x, float *y)
{
    const bpos o = side_cross(p, r, side, sl, sr);
    const int64_t org = side & 1 ? r.y0 : r.x0;
    float t = o.den != 0 ? fl32(o.base - org) + fl64(o.num) / fl32(o.den) : ((side & 1) ? *y : *x);
#if NSPP_VORONOI_CELLS
    if (corner)
        t = fl32(side_start(r, side) - org);
#else
    (void)corner;
#endif
    const float hi = side & 1 ? bc->y1 : bc->x1;
    t = t < 0.0f ? 0.0f : (t > hi ? hi : t);
    const float f = side == 0 ? bc->y0 : (side == 1 ? bc->x1 : (side == 2 ? bc->y1 : bc->x0));
    *x = side & 1 ? f : t;
    *y = side & 1 ? t : f;
}

/* Record that edge (sl, sr) with direction d (integer) meets the bounds at (x, y)
 * (float, relative to the bounds origin; a clipped point's position is recomputed
 * from the exact crossing). */
static int border_add(nspp_voronoi *vd, int *nb, const clipctx *bc, const nspp_point *p, nspp_rect r, float x,
                      float y, int vertex, int sl, int sr, int64_t dx, int64_t dy)
{
    if (*nb >= MAXV)
        return -1;
    nspp_voronoi_border_ *c = &vd->u.x.border[(*nb)++];
#if NSPP_VORONOI_CELLS
    int corner;
    const int side = border_locate(p, r, border_side(bc, x, y), sl, sr, &corner);
#else
    /* Without cells nothing is ordered along the perimeter: the side the float clip found
     * (next to a corner it may be the neighbouring one, and the exact crossing is then
     * clamped to that corner, within round-off of the true point). */
    const int side = border_side(bc, x, y), corner = 0;
#endif
    if (vertex < 0)
        border_pos(bc, p, r, side, sl, sr, corner, &x, &y);
    c->x = x;
    c->y = y;
    c->vertex = (vidx)vertex;
#if NSPP_VORONOI_CELLS
    c->side = (uint8_t)side;
    c->corner = (uint8_t)corner;
    static const int tx[4] = {1, 0, -1, 0}, ty[4] = {0, 1, 0, -1};
    /* sl is left of d: the perimeter just after this point is in sl's cell when the
     * perimeter tangent points to the left of d. */
    int64_t cr = dx * ty[side] - dy * tx[side];
    if (cr == 0) {
        const int ps = (side + 3) & 3;
        cr = dx * ty[ps] - dy * tx[ps];
    }
    c->after = (vidx)(cr > 0 ? sl : sr);
    c->before = (vidx)(cr > 0 ? sr : sl);
#else
    (void)dx, (void)dy; /* which cell follows the point: only the border walk needs it */
#endif
    return *nb - 1;
}

/* An edge of the compacted list: its vertices, and its sites (ranks with cells, which
 * are built by rank; input indices without). */
static ALWAYS_INLINE void edge_keep(nspp_voronoi *vd, int ne, int v0, int v1, const nspp_voronoi_edge *E)
{
    nspp_voronoi_edge *K = &vd->edges[ne];
#if NSPP_VORONOI_CELLS
    const vidx s0 = E->site[0], s1 = E->site[1]; /* ranks until build_cells */
#else
    const vidx s0 = vd->sweep_site[E->site[0]], s1 = vd->sweep_site[E->site[1]];
#endif
    K->vertex[0] = (vidx)v0;
    K->vertex[1] = (vidx)v1;
    K->site[0] = s0;
    K->site[1] = s1;
}

/* Clip the edges to the bounds and compact them in the same pass: an edge with both
 * ends inside is kept as it is, one with an end outside is cut at the bounds (a border
 * point, whose vertex will be nv + its number among the new ones), one that misses the
 * bounds or only touches them is dropped. remap: the kept vertices' new indices, NONE for
 * the others and at index NONE. */
static nspp_status clip_edges(nspp_voronoi *vd, const nspp_point *p, nspp_rect bounds, const vidx *remap, int nv,
                              int *n_border)
{
    /* Relative to the bounds origin (exact for the box's own corners up to 2^24 px). */
    const clipctx bc = {0.0f, 0.0f, fl32((int64_t)bounds.x1 - bounds.x0), fl32((int64_t)bounds.y1 - bounds.y0)};
    int nb = 0, ne = 0, nnew = 0;
    const int n_swept = vd->n_edges; /* a local: the stores below may alias it */
    for (int e = 0; e < n_swept; e++) {
        const nspp_voronoi_edge *E = &vd->edges[e];
        if (E->site[0] < 0)
            continue;
        const int v0 = E->vertex[0], v1 = E->vertex[1];
        const int r0 = remap[v0], r1 = remap[v1]; /* remap[NONE] is NONE */
        if ((r0 | r1) >= 0) {
            edge_keep(vd, ne++, r0, r1, E);
            continue;
        }
        const int in0 = r0 >= 0, in1 = r1 >= 0;
        const nspp_point sl = p[E->site[0]], sr = p[E->site[1]];
        const int64_t dx = (int64_t)sl.y - sr.y, dy = (int64_t)sr.x - sl.x;
        /* Parametrise along the exact direction d from an accurate finite base point
         * (a far-away vertex has a large float error, never use it as the base). */
        const float ux = fl32(dx), uy = fl32(dy);
        float px, py, ta = -INFINITY, tb = INFINITY;
        if (v0 >= 0 && v1 >= 0) {
            const nspp_vec a = vd->vertices[v0], c = vd->vertices[v1];
            const int base0 = in0 || (!in1 && fabsf(a.x) + fabsf(a.y) <= fabsf(c.x) + fabsf(c.y));
            const nspp_vec bp = base0 ? a : c, op = base0 ? c : a;
            px = bp.x;
            py = bp.y;
            const float t_other = ((op.x - px) * ux + (op.y - py) * uy) / (ux * ux + uy * uy);
            if (base0) {
                ta = 0.0f;
                tb = t_other > 0.0f ? t_other : 0.0f;
            } else {
                tb = 0.0f;
                ta = t_other < 0.0f ? t_other : 0.0f;
            }
        } else if (v0 >= 0) {
            px = vd->vertices[v0].x;
            py = vd->vertices[v0].y;
            ta = 0.0f;
        } else if (v1 >= 0) {
            px = vd->vertices[v1].x;
            py = vd->vertices[v1].y;
            tb = 0.0f;
        } else {
            px = 0.5f * (fl32((int64_t)sl.x - bounds.x0) + fl32((int64_t)sr.x - bounds.x0));
            py = 0.5f * (fl32((int64_t)sl.y - bounds.y0) + fl32((int64_t)sr.y - bounds.y0));
        }
        /* Liang-Barsky against the closed bounds. */
        const float pp[4] = {-ux, ux, -uy, uy};
        const float qq[4] = {px - bc.x0, bc.x1 - px, py - bc.y0, bc.y1 - py};
        int sa = -1, sb = -1, reject = 0;
        for (int k = 0; k < 4; k++) {
            if (pp[k] == 0.0f) {
                if (qq[k] < 0.0f)
                    reject = 1;
                continue;
            }
            const float r = qq[k] / pp[k];
            if (pp[k] < 0.0f) {
                if (r > ta) {
                    ta = r;
                    sa = k;
                }
            } else if (r < tb) {
                tb = r;
                sb = k;
            }
        }
        if (in0) {
            ta = 0.0f, sa = -1;
            if (tb < 0.0f)
                tb = 0.0f;
        }
        if (in1) {
            tb = 0.0f, sb = -1;
            if (ta > tb)
                ta = tb;
        }
        if (reject || ta > tb || (!(ta > -INFINITY) || !(tb < INFINITY)))
            continue;
        if (ta == tb) {
            /* Touches the bounds in one point: an inside vertex on the border. */
            const int kv = in0 ? v0 : (in1 ? v1 : NONE);
            if (kv >= 0) {
                if (border_add(vd, &nb, &bc, p, bounds, vd->vertices[kv].x, vd->vertices[kv].y, kv, E->site[0],
                               E->site[1], dx, dy) < 0)
                    return NSPP_ERR_CAPACITY;
            }
            continue;
        }
        int ends[2];
        for (int end = 0; end < 2; end++) {
            const int inside = end ? in1 : in0;
            if (inside) {
                ends[end] = end ? r1 : r0;
                continue;
            }
            const float t = end ? tb : ta;
            const int side = end ? sb : sa;
            float x = px + t * ux, y = py + t * uy;
            /* Snap onto the side that clipped it, clamp the other coordinate. */
            if (side == 0)
                x = bc.x0;
            else if (side == 1)
                x = bc.x1;
            else if (side == 2)
                y = bc.y0;
            else if (side == 3)
                y = bc.y1;
            x = x < bc.x0 ? bc.x0 : (x > bc.x1 ? bc.x1 : x);
            y = y < bc.y0 ? bc.y0 : (y > bc.y1 ? bc.y1 : y);
            if (border_add(vd, &nb, &bc, p, bounds, x, y, NONE, E->site[0], E->site[1], dx, dy) < 0)
                return NSPP_ERR_CAPACITY;
            ends[end] = nv + nnew++;
        }
        edge_keep(vd, ne++, ends[0], ends[1], E);
    }
    vd->n_edges = ne;
    *n_border = nb;
    return NSPP_OK;
}

/* ------------------------------------------------------------------ cells */

#if NSPP_VORONOI_CELLS
/* Write one cell's k >= 2 entries into o[] in walk order from its first: entry j is
 * edge ce[j], entered at vertex from[j] and left at to[j]. at[v] is the entry entered at
 * vertex v (each vertex of a closed cell starts exactly one of its edges, so in a valid
 * diagram every vertex the walk reaches was set by this cell), so each step is O(1).
 * Returns 0 when the walk leaves the cell's entries, or comes back to the first before
 * or not after exactly k steps (never for a valid diagram; the unit tests assert it, and
 * their oracle checks every cell's order). */
static int chain_cell(vidx *o, const vidx *ce, const vidx *from, const vidx *to, int k, vidx *at)
{
    for (int j = 0; j < k; j++)
        at[from[j]] = (vidx)j;
    o[0] = ce[0];
    int cur = at[to[0]];
    for (int j = 1; j < k; j++) {
        if ((unsigned)(cur - 1) >= (unsigned)(k - 1)) /* outside 1 ... k - 1 */
            return 0;
        o[j] = ce[cur];
        cur = at[to[cur]];
    }
    return cur == 0;
}

/* Cell lists: entries gathered per rank (edges come in sweep order, so the fill writes
 * near each other: by input index took 11 % longer at 100 000 sites), then each rank's
 * cell walked straight into its place in cell_edges, listed by input index (a
 * duplicate's cell is empty). site[0] is left of its edge's direction vertex[0] ->
 * vertex[1] (Voronoi edges by construction, border edges run counter-clockwise), so a
 * counter-clockwise walk of site[k]'s cell enters the edge at vertex[k] and leaves it at
 * vertex[1 - k]. Edge sites come in as ranks and leave as input indices. */
static void build_cells(nspp_voronoi *vd, int n, int m)
{
    vidx *rs = vd->u.c.rstart, *cs = vd->cell_start;
    vidx *ce = vd->u.c.ce, *from = vd->u.c.from, *to = vd->u.c.to;
    nspp_voronoi_edge *E = vd->edges;
    const int nv = vd->n_edges, ne = nv + vd->n_border_edges;
    for (int r = 0; r <= m; r++)
        rs[r] = 0;
    for (int e = 0; e < nv; e++) { /* Voronoi edges: two cells each */
        rs[E[e].site[0] + 1]++;
        rs[E[e].site[1] + 1]++;
    }
    for (int e = nv; e < ne; e++) /* border edges: one */
        rs[E[e].site[0] + 1]++;
    /* Output starts by input index (in cs), rank starts as fill cursors (in rs[1 ..]). */
    for (int i = 0; i <= n; i++)
        cs[i] = 0;
    for (int r = 0; r < m; r++) {
        cs[vd->sweep_site[r]] = rs[r + 1];
        rs[r + 1] = (vidx)(rs[r + 1] + rs[r]);
    }
    int k = 0;
    for (int i = 0; i <= n; i++) {
        const int c = cs[i];
        cs[i] = (vidx)k;
        k += c;
    }
    /* Fill, with rs[s] as the cursor of rank s: afterwards rs[s] is rank s + 1's start;
     * each edge's sites become input indices on the way. */
    const vidx *input = vd->sweep_site;
    for (int e = 0; e < nv; e++) {
        const nspp_voronoi_edge D = E[e];
        E[e].site[0] = input[D.site[0]];
        E[e].site[1] = input[D.site[1]];
        int at = rs[D.site[0]]++;
        ce[at] = (vidx)e;
        from[at] = D.vertex[0];
        to[at] = D.vertex[1];
        at = rs[D.site[1]]++;
        ce[at] = (vidx)e;
        from[at] = D.vertex[1];
        to[at] = D.vertex[0];
    }
    for (int e = nv; e < ne; e++) {
        const int at = rs[E[e].site[0]]++;
        E[e].site[0] = input[E[e].site[0]];
        ce[at] = (vidx)e;
        from[at] = E[e].vertex[0];
        to[at] = E[e].vertex[1];
    }
    for (int r = 0, b = 0; r < m; r++) {
        const int end = rs[r], c = end - b;
        vidx *o = vd->u.c.cell_edges + cs[vd->sweep_site[r]];
        if (c >= 2) {
            const int closed = chain_cell(o, ce + b, from + b, to + b, c, vd->u.c.at);
            NSPP_ASSERT(closed);
            (void)closed;
        } else if (c == 1) {
            o[0] = ce[b];
        }
        b = end;
    }
}
#endif

/* ------------------------------------------------------------------ border walk */

/* A new vertex at (x, y) relative to the bounds origin org: stored absolute. */
static int vertex_add(nspp_voronoi *vd, nspp_vec org, float x, float y, unsigned flags)
{
    if (vd->n_vertices >= MAXV)
        return -1;
    const int v = vd->n_vertices++;
    vd->vertices[v].x = x + org.x;
    vd->vertices[v].y = y + org.y;
    vd->vertex_flags[v] = (uint8_t)flags;
    return v;
}

#if NSPP_VORONOI_CELLS
static int border_edge_add(nspp_voronoi *vd, int site, int a, int b)
{
    const int e = vd->n_edges + vd->n_border_edges;
    if (e >= MAXE)
        return -1;
    vd->n_border_edges++;
    vd->edges[e].site[0] = (vidx)site;
    vd->edges[e].site[1] = NONE;
    vd->edges[e].vertex[0] = (vidx)a;
    vd->edges[e].vertex[1] = (vidx)b;
    return e;
}

static nspp_status border_walk(nspp_voronoi *vd, const nspp_point *p, nspp_rect bounds, int nb, int only_site)
{
    const nspp_vec org = {(float)bounds.x0, (float)bounds.y0};
    nspp_voronoi_border_ *B = vd->u.x.border;
    /* Corners relative to the bounds origin (as every position until finish ends). */
    const float w = fl32((int64_t)bounds.x1 - bounds.x0), h = fl32((int64_t)bounds.y1 - bounds.y0);
    const float cxs[4] = {0.0f, w, w, 0.0f};
    const float cys[4] = {0.0f, 0.0f, h, h};
    const float tol = (w + h) * (1.0f / 65536.0f);
    /* Sort the border points counter-clockwise (insertion into a heap order). */
    for (int start = nb / 2 - 1, end = nb;; ) {
        int root;
        if (start >= 0) {
            root = start--;
        } else {
            if (--end <= 0)
                break;
            const nspp_voronoi_border_ t = B[0];
            B[0] = B[end];
            B[end] = t;
            root = 0;
        }
        for (;;) {
            int c = 2 * root + 1;
            if (c >= end)
                break;
            if (c + 1 < end && border_less(p, bounds, tol, &B[c], &B[c + 1]))
                c++;
            if (!border_less(p, bounds, tol, &B[root], &B[c]))
                break;
            const nspp_voronoi_border_ t = B[root];
            B[root] = B[c];
            B[c] = t;
            root = c;
        }
    }
    /* Several edges leaving one vertex on the bounds: one entry whose `after` is the
     * end of their chain. */
    int m = 0;
    for (int i = 0; i < nb;) {
        int j = i + 1;
        while (j < nb && B[j].vertex == B[i].vertex)
            j++;
        int last = j - 1;
        for (int k = i; k < j; k++) {
            int is_before = 0;
            for (int q = i; q < j; q++)
                if (q != k && B[q].before == B[k].after)
                    is_before = 1;
            if (!is_before) {
                last = k;
                break;
            }
        }
        nspp_voronoi_border_ t = B[i];
        t.after = B[last].after;
        B[m++] = t;
        i = j;
    }
    nb = m;
    int corner_v[4] = {NONE, NONE, NONE, NONE};
    for (int i = 0; i < nb; i++) {
        const int side = B[i].side;
        if (B[i].corner) {
            corner_v[side] = B[i].vertex;
            vd->vertex_flags[B[i].vertex] |= NSPP_VORONOI_VERTEX_CORNER;
        }
    }
    for (int k = 0; k < 4; k++) {
        if (corner_v[k] < 0) {
            corner_v[k] = vertex_add(vd, org, cxs[k], cys[k], NSPP_VORONOI_VERTEX_BORDER | NSPP_VORONOI_VERTEX_CORNER);
            if (corner_v[k] < 0)
                return NSPP_ERR_CAPACITY;
        }
    }
    if (nb == 0) {
        /* One cell is the whole box. */
        for (int k = 0; k < 4; k++)
            if (border_edge_add(vd, only_site, corner_v[k], corner_v[(k + 1) & 3]) < 0)
                return NSPP_ERR_CAPACITY;
        return NSPP_OK;
    }
    for (int i = 0; i < nb; i++) {
        const nspp_voronoi_border_ *a = &B[i], *b = &B[(i + 1) % nb];
        int from = a->vertex;
        /* Corners strictly after a and strictly before b, cyclically. */
        const int stop = b->side + (i + 1 == nb ? 4 : 0);
        for (int k = a->side + 1; k <= stop; k++) {
            const int cv = corner_v[k & 3];
            if (k == stop && cv == b->vertex)
                break;
            if (border_edge_add(vd, a->after, from, cv) < 0)
                return NSPP_ERR_CAPACITY;
            from = cv;
        }
        if (from != b->vertex)
            if (border_edge_add(vd, a->after, from, b->vertex) < 0)
                return NSPP_ERR_CAPACITY;
    }
    return NSPP_OK;
}
#endif

/* ------------------------------------------------------------------ entry point */

/* Whether the circle centre a + (nx, ny) / d (t = {nx, ny, d}, d > 0) lies in the closed
 * bounds (side = x0, x1, y0, y1), exactly: per side the sign of n - lo d (x0, y0) or
 * hi d - n (x1, y1), lo and hi the sides relative to a (below 2^25: coordinates within
 * NSPP_VORONOI_COORD_LIMIT). A centre exactly on a side gets that coordinate of its float
 * position (*pos, relative to the bounds origin; wh the box's width and height) set to
 * the side. Small spans (d < 2^22, |n| < 2^32) in int64, else 128-bit products. */
NSPP_VORONOI_NOINLINE static int vertex_place(int small, const int32_t a[2], const int64_t t[3], const int32_t side[4],
                                              const float wh[2], nspp_vec *pos)
{
    const int64_t d = t[2];
    int in = 1;
    for (int k = 0; k < 4; k++) {
        const int64_t n = t[k >> 1], lim = (int64_t)side[k] - a[k >> 1];
        int c; /* sign of n - lim d */
        if (small || !NSPP_VORONOI_WIDE) {
            const int64_t ld = SMUL((int32_t)lim, (int32_t)d); /* |lim| < 2^26, d < 2^22 */
            c = (n > ld) - (n < ld);
        } else {
            c = vw_cmp(vw_mul(n, 1), vw_mul(lim, d));
        }
        if (k & 1)
            c = -c; /* >= 0: on the inner side of side k */
        if (c < 0)
            in = 0;
        else if (c == 0)
            *(k < 2 ? &pos->x : &pos->y) = (k & 1) ? wh[k >> 1] : 0.0f;
    }
    return in;
}

/* p: the sites in sweep order, m of them, n input sites; small: the sweep's span flag. */
NSPP_VORONOI_NOINLINE static nspp_status finish(nspp_voronoi *vd, const nspp_point *p, int n, int m, nspp_rect bounds,
                                                int merged, int small)
{
    const nspp_vec org = {(float)bounds.x0, (float)bounds.y0};
    /* Positions relative to the bounds origin until the end (clipping and border points
     * keep the box's resolution wherever it lies, tests/data/fuzz_voronoi_top_range_clip.bin). */
    const clipctx bc = {0.0f, 0.0f, fl32((int64_t)bounds.x1 - bounds.x0), fl32((int64_t)bounds.y1 - bounds.y0)};
    /* Resolve merged vertices, drop dead edges' references. */
    for (int e = 0; merged && e < vd->n_edges; e++) {
        nspp_voronoi_edge *E = &vd->edges[e];
        if (E->site[0] < 0)
            continue;
        for (int k = 0; k < 2; k++)
            if (E->vertex[k] >= 0)
                E->vertex[k] = (vidx)vfind(vd, E->vertex[k]);
    }
    /* Vertex positions from their sites, and which are kept: those inside the bounds
     * (each is an end of kept edges: its live edges start inside), numbered in order in
     * remap[] (NONE: dropped, or merged into another); clip_edges compacts the edges with
     * these indices. */
    const float margin = 4e-6f * (bc.x1 + bc.y1), wh[2] = {bc.x1, bc.y1};
    const int32_t side[4] = {bounds.x0, bounds.x1, bounds.y0, bounds.y1};
    const float hi_x = wh[0] - margin, hi_y = wh[1] - margin;
#define CLEARLY_INSIDE(x, y) ((x) > margin && (x) < hi_x && (y) > margin && (y) < hi_y)
    vidx *remap = vd->u.x.remap + 1; /* remap[NONE]: an edge's missing end */
    remap[NONE] = NONE;
    int nv = 0;
    const int n_vert = vd->n_vertices; /* a local: the stores below may alias it */
    for (int v = 0; v < n_vert; v++) {
#if NSPP_VORONOI_WIDE
        /* The position is in place (circle_event); the circle only near a side (and in
         * the unit tests, which check the margin below). A vertex merged into another has
         * a NaN x there, never clearly inside. */
        const float x = vd->vertices[v].x, y = vd->vertices[v].y;
#ifndef NSPP_UNIT_TESTING
        if (CLEARLY_INSIDE(x, y)) {
            remap[v] = (vidx)nv++;
            continue;
        }
#endif
#endif
        if (merged && vd->u.s.vparent[v] != v) {
            remap[v] = NONE;
            continue;
        }
        vidx t[4];
        vt_get(vd, v, t);
        const nspp_point a = p[t[0]];
        int64_t terms[3];
        circle_terms(a, p[t[1]], p[t[2]], terms);
#if !NSPP_VORONOI_WIDE
        const float d = fl_cross(terms[2]);
        const float x = fl32((int64_t)a.x - bounds.x0) + fl64(terms[0]) / d;
        const float y = fl32((int64_t)a.y - bounds.y0) + fl64(terms[1]) / d;
#endif
        /* Clearly inside (the usual case), or decided exactly: within float round-off of
         * a side (below 1e-6 (w + h) for a position near the box; the margin is 4 times
         * that) or outside; a vertex exactly on a side is snapped onto it (clip_edges then
         * sees an edge that leaves there touch the box). */
        nspp_vec *pos = &vd->vertices[v];
        pos->x = x;
        pos->y = y;
        const int32_t at[2] = {a.x, a.y};
        const int inside = CLEARLY_INSIDE(x, y) || vertex_place(small, at, terms, side, wh, pos);
#ifdef NSPP_UNIT_TESTING
        { /* the unit tests check the margin against the exact decision */
            nspp_vec probe = {x, y};
            NSPP_ASSERT(inside == vertex_place(small, at, terms, side, wh, &probe));
        }
#endif
        remap[v] = (vidx)(inside ? nv++ : NONE);
    }
#undef CLEARLY_INSIDE
    int nb = 0;
    nspp_status st = clip_edges(vd, p, bounds, remap, nv, &nb);
    if (st != NSPP_OK)
        return st;
    /* Compact the vertices; from here on positions are absolute px. */
    for (int v = 0; v < n_vert; v++) {
        const int r = remap[v];
        if (r < 0)
            continue;
        vd->vertices[r].x = vd->vertices[v].x + org.x;
        vd->vertices[r].y = vd->vertices[v].y + org.y;
        vd->vertex_flags[r] = 0;
    }
    vd->n_vertices = nv;
    /* Border points: a vertex on the bounds is flagged, the others are new vertices in
     * their order (the indices clip_edges gave them). */
    for (int i = 0; i < nb; i++) {
        nspp_voronoi_border_ *c = &vd->u.x.border[i];
        if (c->vertex >= 0) {
            c->vertex = remap[c->vertex];
            vd->vertex_flags[c->vertex] = NSPP_VORONOI_VERTEX_BORDER;
        } else {
            const int v = vertex_add(vd, org, c->x, c->y, NSPP_VORONOI_VERTEX_BORDER);
            if (v < 0)
                return NSPP_ERR_CAPACITY;
            c->vertex = (vidx)v;
        }
    }
    vd->n_border_edges = 0;
#if NSPP_VORONOI_CELLS
    st = border_walk(vd, p, bounds, nb, 0); /* rank 0: the one cell when no edge meets the bounds */
    if (st != NSPP_OK)
        return st;
    build_cells(vd, n, m); /* and edge sites back to input indices */
#else
    (void)n;
    (void)m;
#endif
    return NSPP_OK;
}

nspp_status nspp_voronoi_build(nspp_voronoi *vd, const nspp_point *sites, int n, nspp_rect bounds)
{
    NSPP_ASSERT(vd != NULL);
    NSPP_ASSERT(sites != NULL || n == 0);
    if (n < 0 || bounds.x0 >= bounds.x1 || bounds.y0 >= bounds.y1)
        return NSPP_ERR_INVALID;
    if (n > NSPP_MAX_SITES)
        return NSPP_ERR_CAPACITY;
    if (bounds.x0 < -NSPP_VORONOI_COORD_LIMIT || bounds.x1 > NSPP_VORONOI_COORD_LIMIT ||
        bounds.y0 < -NSPP_VORONOI_COORD_LIMIT || bounds.y1 > NSPP_VORONOI_COORD_LIMIT)
        return NSPP_ERR_RANGE;
    /* One pass: the bounds lie within the coordinate range, so only a site outside them
     * can be out of it (NSPP_ERR_RANGE before NSPP_ERR_INVALID, whatever the order). */
    int32_t xmin = 0, xmax = 0, ymin = 0, ymax = 0;
    int outside = 0;
    if (n > 0) {
        xmin = xmax = sites[0].x;
        ymin = ymax = sites[0].y;
    }
    for (int i = 0; i < n; i++) {
        const nspp_point s = sites[i];
        if (s.x < bounds.x0 || s.x > bounds.x1 || s.y < bounds.y0 || s.y > bounds.y1) {
            if (s.x < -NSPP_VORONOI_COORD_LIMIT || s.x > NSPP_VORONOI_COORD_LIMIT || s.y < -NSPP_VORONOI_COORD_LIMIT ||
                s.y > NSPP_VORONOI_COORD_LIMIT)
                return NSPP_ERR_RANGE;
            outside = 1;
        }
        xmin = s.x < xmin ? s.x : xmin;
        xmax = s.x > xmax ? s.x : xmax;
        ymin = s.y < ymin ? s.y : ymin;
        ymax = s.y > ymax ? s.y : ymax;
    }
    if (n > 0 && ((int64_t)xmax - xmin > NSPP_VORONOI_SPAN_LIMIT || (int64_t)ymax - ymin > NSPP_VORONOI_SPAN_LIMIT))
        return NSPP_ERR_RANGE;
    if (outside)
        return NSPP_ERR_INVALID;

    vd->n_sites = n;
    vd->n_duplicates = 0;
    vd->n_vertices = 0;
    vd->n_edges = 0;
    vd->n_border_edges = 0;
    sweep w = {.vd = vd,
               .p = vd->sweep_xy,
               .ymin = ymin,
               .ymax = ymax,
               .key_clamp = (hkey)((uint64_t)((int64_t)ymax - ymin + 1) * KEY_ONE),
               .span_y = 2.0f * fl32((int64_t)ymax - ymin + 1),
               .small = (int64_t)xmax - xmin <= SMALL_SPAN && (int64_t)ymax - ymin <= SMALL_SPAN,
#if NSPP_VORONOI_WIDE
               .bx0 = bounds.x0,
               .by0 = bounds.y0,
#endif
    };
    vidx *o = vd->u.s.order;
    sort_sites(vd, n, sites, xmin, xmax, ymin, ymax);
    /* About sqrt(n / 2) hint buckets (uniform sites keep about sqrt(n) arcs on the
     * beach line; measured at n = 1000 and 100 000: fewer buckets go stale less often,
     * the hint then serves 96-98 % of the sites with 0.7 list steps on average; the
     * planner's 191 sites of fig12b take 5 k instructions fewer with 8 buckets than with
     * sqrt(n) / 2 = 6, n = 1 000 and 100 000 within 0.3 % either way). */
    w.xmin = xmin;
    w.x_cells = (int32_t)((int64_t)xmax - xmin + 1);
    w.n_hints = 1;
    while (w.n_hints < NSPP_VORONOI_HINTS && 2 * (w.n_hints + 1) * (w.n_hints + 1) <= n)
        w.n_hints++;
    for (int k = 0; k < w.n_hints; k++)
        vd->u.s.hint[k] = NONE;
    /* Bands for the event queue: a key's bits above band_kshift, so 2^(band_kshift -
     * KEY_BITS) rows each, as many as fit 2 n + 1 (the heads hold 2 NSPP_MAX_SITES + 2
     * with the band after the last site; on fig12b's 191 sites bands of 4 rows beat 8
     * and 2, measured: make bench-fw). Sites denser than 2 a row share a row's heap with
     * hundreds of events (100 000 sites on 880 rows: 98 on average), so a row is cut into
     * 2^(KEY_BITS - band_kshift) parts, up to n / 2 bands and none narrower than
     * 64 KEY_TOL (7 events, and time per site at 100 000 sites from 1.40-1.52 to 1.36-1.41
     * times that at 1 000, make bench-voronoi); whole rows only in the narrow build (a
     * firmware's few sites on up to 1 023 rows). */
    const hkey key_rows = w.key_clamp; /* (ymax - ymin + 1) * KEY_ONE */
    const hkey cap = (hkey)(2 * (hkey)n + 1);
    int ks = KEY_BITS;
    while (((key_rows - 1) >> ks) + 1 > cap)
        ks++;
    while (ks > BAND_MIN_KSHIFT && !WHOLE_ROWS_ONLY && ((key_rows - 1) >> (ks - 1)) + 1 <= (hkey)n / 2u)
        ks--;
    w.band_kshift = ks;
    w.n_bands = (int)(((key_rows - 1) >> ks) + 1);
    band_set(&w, 0);
    w.n_waiting = 0;
    for (int k = 0; k <= w.n_bands; k++)
        vd->u.s.bhead[k] = NONE;
    /* Duplicates: the first occurrence (lowest index) owns the cell. From here on a site
     * is its rank r among the distinct sites in sweep order (sweep_xy[r]; sweep_site[r]
     * is its input index): the sweep and the clipping read sites, and write vertices and
     * edges, in memory order (100 000 uniform sites: 26 % less time than in input
     * order). finish() turns ranks back into input indices. */
    int m = 0;
    for (int i = 0; i < n; i++) {
        const int s = o[i];
        if (m > 0 && vd->sweep_xy[m - 1].x == sites[s].x && vd->sweep_xy[m - 1].y == sites[s].y) {
            vd->site_rep[s] = vd->sweep_site[m - 1];
            vd->n_duplicates++;
        } else {
            vd->site_rep[s] = (vidx)s;
            vd->sweep_site[m] = (vidx)s;
            vd->sweep_xy[m++] = sites[s];
        }
    }
    const nspp_point *ps = vd->sweep_xy;
    nspp_status st = NSPP_OK;
    if (m > 0) {
        /* First row: arcs side by side, vertical edges from -infinity. */
        int i = 0, last = NONE;
        const int32_t y0 = ps[0].y;
        for (; i < m && ps[i].y == y0; i++) {
            const int x = arc_new(&w, i);
            if (x < 0)
                return NSPP_ERR_CAPACITY;
            if (last >= 0) {
                const int e = edge_new(&w, vd->u.s.arcs[last].site, i, NONE);
                if (e < 0)
                    return NSPP_ERR_CAPACITY;
                vd->u.s.arcs[x].bp = (vidx)(2 * e + 1);
            }
            arc_insert_after(&w, last, x);
            last = x;
        }
        /* Key of the next site (a site at y goes before events with floor(y_e) >= y) and
         * its band; past the last site, above every key (key_clamp + 2^31 at most) and
         * every band. */
        hkey site_key;
        int site_band;
#define NEXT_SITE()                                                                            \
    (site_key = i < m ? (hkey)((hkey)(ps[i].y - ymin) * KEY_ONE) : (hkey)~(hkey)0,           \
     site_band = i < m ? (int)(site_key >> w.band_kshift) : INT_MAX)
        NEXT_SITE();
        /* The heap holds the events of the bands up to the sweep's: heap events before a
         * site of a later band come first; an empty heap lets the next band in. */
        while (st == NSPP_OK) {
            if (w.n_heap > 0 && site_key > vd->u.s.hkey[0]) {
                if (BAND_MIN_KSHIFT < KEY_BITS && vd->u.s.hkey[0] >= w.band_guard)
                    band_join(&w); /* see band_set */
                else
                    st = circle_event(&w);
            } else if (site_band <= w.band) {
                st = site_event(&w, i++);
                NEXT_SITE();
            } else if (w.n_waiting > 0) {
                band_join(&w);
            } else if (i < m) {
                band_set(&w, site_band); /* no event waits before it */
            } else {
                break;
            }
        }
#undef NEXT_SITE
    }
    if (st != NSPP_OK)
        return st;
    if (n == 0) {
#if NSPP_VORONOI_CELLS
        vd->cell_start[0] = 0;
#endif
        return NSPP_OK;
    }
    return finish(vd, ps, n, m, bounds, w.merged, SWEEP_SMALL(&w));
}

#if NSPP_VORONOI_CELLS
int nspp_voronoi_cell(const nspp_voronoi *vd, int i, const nspp_vor_index **edges)
{
    NSPP_ASSERT(vd != NULL && edges != NULL);
    NSPP_ASSERT(i >= 0 && i < vd->n_sites);
    *edges = vd->u.c.cell_edges + vd->cell_start[i];
    return vd->cell_start[i + 1] - vd->cell_start[i];
}
#endif
