/* Shared by the Voronoi sources (internal; docs/voronoi-internals.md has the file map):
 * the scratch layout behind nspp_voronoi's opaque bytes, the sweep state, the event key
 * format, the predicates more than one phase needs, and the calls between the phases.
 *
 *   ../voronoi.c  nspp_voronoi_build: input checks, duplicates, the phases in order
 *   sort.c        sites by (y, x): radix sort
 *   sweep.c       the sweep: beach line (skip list), site and circle events, vertex
 *                 merging, event keys and the event queue (heap and band lists)
 *   events.c      the exact order of two circle events that their keys leave open
 *   clip.c        vertices inside the bounds, edges clipped, border points
 *   cells.c       border edges and each site's cell (NSPP_VORONOI_CELLS)
 *   arith.h       the integer and float arithmetic and its variants
 *
 * One translation unit: src/voronoi.c includes the phase sources in the order above (they
 * are not compiled on their own), so every function between the phases is static and the
 * compiler inlines and allocates registers across them as in a single file. */
#ifndef NSPP_VORONOI_INTERNAL_H
#define NSPP_VORONOI_INTERNAL_H

#include <stddef.h>
#include <string.h>

#include <nspp/voronoi.h>

#include "arith.h"

/* The float error bounds (event keys, the inside margin, border positions) and the NaN
 * mark of a merged vertex hold for IEEE 754 arithmetic only. */
#if defined(__FAST_MATH__) || (defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__)
#error "the Voronoi sources need IEEE 754 arithmetic: build them without -ffast-math / -ffinite-math-only"
#endif

typedef nspp_vor_index vidx;

#define NONE NSPP_VORONOI_NONE
#define MAXV NSPP_VORONOI_MAX_VERTICES
#define MAXE NSPP_VORONOI_MAX_EDGES
#define MAXA (2 * NSPP_MAX_SITES)
#define SKIP_LEVELS NSPP_VORONOI_SKIP_LEVELS_
#define SKIP_TOWERS NSPP_VORONOI_SKIP_TOWERS_

/* Inlining (NSPP_VORONOI_INLINE_HOT). HOT_INLINE: small hot helpers inlined where a
 * call's register saves cost more than the body (the heap's sift-down, the band lists'
 * join and unlink, the beach line's insertion and breakpoint test). COLD_CALL: kept out
 * of line otherwise, as are the event handlers, the vertex placement and the site sort,
 * each called from one place, which inlined make the Cortex-M4F code larger or (the
 * sort) leave the sweep loop fewer registers. */
#if defined(__GNUC__)
#define VOR_PURE __attribute__((pure))
#else
#define VOR_PURE
#endif

#if NSPP_VORONOI_INLINE_HOT
#define HOT_INLINE ALWAYS_INLINE
#define COLD_CALL
#else
#define HOT_INLINE
#if defined(__GNUC__)
#define COLD_CALL __attribute__((noinline))
#else
#define COLD_CALL
#endif
#endif

/* ------------------------------------------------------------------ scratch layout */

/* Event key, relative to the lowest site row ymin: (floor(y_e) - ymin) * 2^KEY_BITS +
 * fraction * 2^KEY_BITS (fraction within 2^-20 px, or 2^-23 from the double
 * evaluation), or after the last site (ymax - ymin + 1) * 2^KEY_BITS + the bits of the
 * float y_e - ymax - 1 (within 1e-6 relative). 64-bit keys (spans up to 2^20 - 1):
 * KEY_BITS 24, keys < 2^44 + 2^31. 32-bit keys (spans up to 1023): KEY_BITS 21 and the
 * float's bits halved, keys < 2^31 + 2^30, one compare on the Cortex-M4F. KEY_TOL is
 * 2^-16 px either way, 16 times the fraction's error. The site sort key is (y - ymin)
 * 2^b + (x - xmin): 40 or 20 bits. */
#if NSPP_VORONOI_KEY64
typedef uint64_t hkey;
typedef uint64_t skey;
#define KEY_BITS 24
#define KEY_TOL_SHIFT 8
#define KEY_FLOAT_SHIFT 0
#else
typedef uint32_t hkey;
typedef uint32_t skey;
#define KEY_BITS 21
#define KEY_TOL_SHIFT 5
#define KEY_FLOAT_SHIFT 1
#endif
#define KEY_TOL (1u << KEY_TOL_SHIFT)
#define KEY_ONE ((hkey)1 << KEY_BITS)
/* Narrowest band: 64 KEY_TOL (about 7 events at 100 000 sites); whole rows without
 * NSPP_VORONOI_ROW_PARTS. */
#if NSPP_VORONOI_ROW_PARTS
#define BAND_MIN_KSHIFT (KEY_TOL_SHIFT + 6)
#else
#define BAND_MIN_KSHIFT KEY_BITS
#endif

/* Beach-line arc: its site, the skip list's links (level 1 prev/next, level 2, levels 3
 * and up through its tower), the edge end its left breakpoint traces (2 edge + end) and
 * where its event is (heap position, a band list, none, or dead). */
typedef struct vor_arc {
    vidx site;
    vidx prev, next;
    vidx prev2, next2, tower;
    vidx bp;
    vidx heap;
#if NSPP_VORONOI_ARC_POS
    nspp_point pt; /* the site's position */
#endif
} vor_arc;

/* A border point: where an edge meets the bounds. */
typedef struct vor_border {
    float x, y;    /* position on the bounds, relative to their origin */
    vidx vertex;   /* the vertex there (NONE until created) */
    vidx after;    /* site whose cell follows it along the perimeter */
    vidx before;   /* site whose cell precedes it */
    uint8_t side;  /* 0: y = y0, 1: x = x1, 2: y = y1, 3: x = x0 (exact) */
    uint8_t corner; /* exactly the side's start corner */
} vor_border;

/* Each phase's scratch overlays the others'. */
typedef union vor_phases {
    struct { /* the sweep */
        vidx order[NSPP_MAX_SITES]; /* sites by (y, x) */
        vor_arc arcs[MAXA];
        /* beach-line skip list: levels 3 ... of the arcs that reach them */
        vidx tprev[SKIP_TOWERS][SKIP_LEVELS - 2];
        vidx tnext[SKIP_TOWERS][SKIP_LEVELS - 2];
        vidx theight[SKIP_TOWERS];
        hkey hkey[MAXA];               /* event heap: keys */
        vidx harc[MAXA];               /* event heap: the arc of each key */
        hkey akey[MAXA];               /* events waiting in band lists: keys */
        vidx bnext[MAXA], bprev[MAXA]; /* band list links */
        vidx bhead[MAXA + 2];          /* first waiting arc of each band */
#if NSPP_VORONOI_TIE_CACHE
        int64_t eterm[MAXA][4]; /* each queued event's circle terms, for exact ties */
#endif
        vidx vparent[MAXV];            /* merged vertices (union-find) */
        vidx hint[NSPP_VORONOI_HINTS]; /* per x bucket: arc of its last site */
#if NSPP_VORONOI_VTRIPLE_
        vidx vtriple[MAXV][4]; /* a vertex's sites and tag */
#endif
    } s;
    struct { /* the site sort */
        skey key[NSPP_MAX_SITES], key2[NSPP_MAX_SITES];
        vidx idx[NSPP_MAX_SITES], idx2[NSPP_MAX_SITES];
        vidx count[257]; /* one digit's counts (here, not in the sort's stack frame: see
                          * docs/voronoi-internals.md) */
    } r;
    struct { /* the clipping */
        vor_border border[MAXV];
        vidx remap[MAXV + 1]; /* from index NONE on */
    } x;
#if NSPP_VORONOI_CELLS
    struct { /* the cells; cell_edges is output (NSPP_VORONOI_CELL_EDGES) */
        vidx cell_edges[NSPP_VORONOI_MAX_CELL_ENTRIES];
        /* cell walk: the entries per rank (edge, the vertices it is entered and left at),
         * the entry entered at a vertex, rank starts */
        vidx ce[NSPP_VORONOI_MAX_CELL_ENTRIES];
        vidx from[NSPP_VORONOI_MAX_CELL_ENTRIES], to[NSPP_VORONOI_MAX_CELL_ENTRIES];
        vidx at[MAXV];
        vidx rstart[NSPP_MAX_SITES + 1];
    } c;
#endif
} vor_phases;

/* The scratch: the distinct sites in sweep order, which every phase works in (memory
 * order follows the sweep), the input index of each, and the phases. */
typedef struct vor_scratch {
    nspp_point sweep_xy[NSPP_MAX_SITES];
    vidx sweep_site[NSPP_MAX_SITES];
    vor_phases u;
} vor_scratch;

/* nspp_voronoi with its scratch laid out (the same bytes): the scratch is reached as a
 * member of the whole object, so its addresses fold into the object's (one base
 * register and an offset, as for the public arrays). */
typedef struct vor_full {
    int n_sites, n_duplicates, n_vertices, n_edges, n_border_edges;
    nspp_vec vertices[MAXV];
    uint8_t vertex_flags[MAXV];
    nspp_voronoi_edge edges[MAXE];
    vidx site_rep[NSPP_MAX_SITES];
#if NSPP_VORONOI_CELLS
    vidx cell_start[NSPP_MAX_SITES + 1];
#endif
    vor_scratch m;
} vor_full;

#define VOR_SCRATCH(vd) (&((vor_full *)(void *)(vd))->m)
#define VOR_CSCRATCH(vd) (&((const vor_full *)(const void *)(vd))->m)

_Static_assert(sizeof(vor_full) == sizeof(nspp_voronoi) && offsetof(vor_full, m) == offsetof(nspp_voronoi, scratch_) &&
                   offsetof(vor_full, site_rep) == offsetof(nspp_voronoi, site_rep),
               "vor_full is nspp_voronoi with its scratch laid out");

_Static_assert(sizeof(vor_scratch) <= sizeof(((nspp_voronoi *)0)->scratch_) &&
                   sizeof(((nspp_voronoi *)0)->scratch_) - sizeof(vor_scratch) < sizeof(nspp_voronoi_align_),
               "NSPP_VORONOI_SCRATCH_BYTES (voronoi.h) counts the scratch layout exactly");
/* NSPP_VORONOI_CELL_EDGES (voronoi.h) finds the cell lists there (the first member of u.c). */
_Static_assert(offsetof(vor_scratch, u) == NSPP_VORONOI_SITES_BYTES_, "the phases after the sites");
_Static_assert(NSPP_MAX_SITES <= 5000 || sizeof(vidx) == 4, "16-bit indices need NSPP_MAX_SITES <= 5000");
/* The clipping writes remap while it still reads the sweep's vertex links and sites. */
_Static_assert(offsetof(vor_phases, x.remap) + sizeof(((vor_phases *)0)->x.remap) <= offsetof(vor_phases, s.vparent),
               "remap below the vertex links");
#if NSPP_VORONOI_VTRIPLE_
_Static_assert(offsetof(vor_phases, x.remap) + sizeof(((vor_phases *)0)->x.remap) <= offsetof(vor_phases, s.vtriple),
               "remap below the vertex sites");
#endif
_Static_assert(6 * (long)NSPP_MAX_SITES + 4 < (sizeof(vidx) == 2 ? 32767L : 2147483647L), "cell index range");

/* ------------------------------------------------------------------ sweep state */

typedef struct sweep {
    nspp_voronoi *vd;
    const nspp_point *p; /* the distinct sites in sweep order */
    int n_towers; /* skip-list towers handed out (arc_insert_after) */
    int n_arcs;
    int n_heap;
    int32_t ymin, ymax;
    hkey key_clamp; /* (ymax - ymin + 1) * KEY_ONE: keys of events after the last site */
    float span_y;   /* 2 (ymax - ymin + 1): bounds lim in event_floor */
    int small;      /* span <= SMALL_SPAN in x and y: the 64-bit predicates (see below) */
    int merged;     /* vertices merged into another (union-find links set) */
    int32_t xmin;    /* smallest site x */
    int32_t x_cells; /* xmax - xmin + 1: the x range the hint buckets divide */
    int32_t n_hints; /* hint buckets in use: about sqrt(n) / 2, at most NSPP_VORONOI_HINTS */
    int band;        /* events of bands <= band are in the heap, later ones wait in lists */
    int n_bands;     /* row bands of the sweep, band n_bands: events after the last site */
    int band_kshift; /* band of an event: its key >> band_kshift (rows or parts of rows) */
    hkey band_guard; /* parts of rows: a first event keyed from here waits for the next band */
    int n_waiting;   /* events in the band lists */
    int32_t bx0, by0; /* the bounds' origin: vertex positions are relative to it */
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
 * paths compute the same exact signs, so the output is the same bit for bit
 * (NSPP_VORONOI_CHECKS builds assert small == wide on every exact event comparison). */
#define SMALL_SPAN 1023

/* Without NSPP_VORONOI_INT128 spans above SMALL_SPAN are NSPP_ERR_RANGE and the 128-bit
 * and multiword branches are dead code (the flag is a constant 1). */
#define SWEEP_SMALL(w) (!NSPP_VORONOI_INT128 || (w)->small)

/* The site position of arc x: kept in the arc (NSPP_VORONOI_ARC_POS) or looked up. */
#if NSPP_VORONOI_ARC_POS
#define ARC_PT(w, A, x) ((A)[x].pt)
#else
#define ARC_PT(w, A, x) ((w)->p[(A)[x].site])
#endif

/* arcs[].heap: a heap position (>= 0), NONE (no event), ARC_DEAD (off the beach line),
 * or ARC_WAITING - b (<= -3: the event waits in band b's list). */
#define ARC_DEAD (-2)
#define ARC_WAITING (-3)

/* Test knobs (NSPP_VORONOI_CHECKS builds; constants otherwise): whole-row bands only; no
 * hints (every site searched down the skip list); a height limit for the arcs after the
 * head (> 0); a smaller tower pool (> 0: that many, the head's included); and the steps
 * skip-list searches took. */
#if NSPP_VORONOI_CHECKS
extern int nspp_voronoi_test_whole_rows, nspp_voronoi_test_no_hints, nspp_voronoi_test_max_height,
    nspp_voronoi_test_towers;
extern long nspp_voronoi_test_find_steps;
#define WHOLE_ROWS_ONLY (nspp_voronoi_test_whole_rows != 0)
#define TEST_NO_HINTS (nspp_voronoi_test_no_hints != 0)
#define TEST_MAX_HEIGHT(h)                                                                     \
    (nspp_voronoi_test_max_height > 0 && (h) > nspp_voronoi_test_max_height ? nspp_voronoi_test_max_height : (h))
#define TOWERS_FULL(w) ((w)->n_towers >= (nspp_voronoi_test_towers > 0 ? nspp_voronoi_test_towers : SKIP_TOWERS))
#define FIND_STEP() (nspp_voronoi_test_find_steps++)
#else
#define WHOLE_ROWS_ONLY 0
#define TEST_NO_HINTS 0
#define TEST_MAX_HEIGHT(h) (h)
#define TOWERS_FULL(w) ((w)->n_towers >= SKIP_TOWERS)
#define FIND_STEP() ((void)0)
#endif

/* Band of an event key: rows (or parts of rows) from ymin; n_bands after the last site. */
static inline int event_band(const sweep *w, hkey key)
{
    return key >= w->key_clamp ? w->n_bands : (int)(key >> w->band_kshift); /* < n_bands <= 2 n + 1 */
}

/* ------------------------------------------------------------------ shared predicates */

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

/* ------------------------------------------------------------------ vertices */

/* A vertex's sites and a tag during the sweep: the low 16 bits of its event's exact
 * floor (0xffff after the last site), a filter for coincidence tests. In an array of
 * their own (NSPP_VORONOI_VTRIPLE_), or in the vertex's output slot. */
#if NSPP_VORONOI_VTRIPLE_
static inline void vt_get(const nspp_voronoi *vd, int v, vidx t[4])
{
    const vidx *s = VOR_CSCRATCH(vd)->u.s.vtriple[v];
    t[0] = s[0];
    t[1] = s[1];
    t[2] = s[2];
    t[3] = s[3];
}
#else
static inline void vt_get(const nspp_voronoi *vd, int v, vidx t[4])
{
    memcpy(t, &vd->vertices[v], 4 * sizeof(vidx));
}
#endif

/* Root of vertex v's merge set (path compression). */
static ALWAYS_INLINE int vfind(nspp_voronoi *vd, int v)
{
    vidx *par = VOR_SCRATCH(vd)->u.s.vparent;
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

/* A new vertex at (x, y) relative to the bounds origin org: stored absolute. */
static inline int vertex_add(nspp_voronoi *vd, nspp_vec org, float x, float y, unsigned flags)
{
    if (vd->n_vertices >= MAXV)
        return -1;
    const int v = vd->n_vertices++;
    vd->vertices[v].x = x + org.x;
    vd->vertices[v].y = y + org.y;
    vd->vertex_flags[v] = (uint8_t)flags;
    return v;
}

/* ------------------------------------------------------------------ border geometry */

/* Exact position where the bisector of sites a, b meets the line of side k
 * (0: y = y0, 1: x = x1, 2: y = y1, 3: x = x0): the coordinate along the side is
 * base + num / den with den > 0 (den == 0: the bisector is parallel to the side). */
typedef struct bpos {
    int64_t base, num, den;
} bpos;

/* The exact crossing of bisector (a, b) with the line of side k (bpos). From
 * 2 (P - A).u = |u|^2, u = B - A: |u| components <= 2^20 (span), a bounds coordinate
 * minus a site coordinate < 2^32, so |num| <= 2^41 + 2^53 < 2^54 and
 * 0 <= den <= 2^21 (int64). Float positions never order border points: at 2^22 two
 * crossings 1/4 px apart round to one float (tests/data/fuzz_voronoi_border_tie.bin). */
static inline bpos side_cross(const nspp_point *p, nspp_rect r, int side, int a, int b)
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

/* ------------------------------------------------------------------ between the phases */

/* sort.c: the sites by (y, x, index) into the sweep's order array (u.s.order). */
static void nspp_vor_sort_sites(nspp_voronoi *vd, int n, const nspp_point *p, int32_t xmin, int32_t xmax,
                                int32_t ymin, int32_t ymax);

/* sweep.c: the sweep over the m distinct sites (sweep_xy) of the n input sites
 * in the box xmin ... xmax, ymin ... ymax; vertex positions relative to the bounds'
 * origin. *merged: vertices merged into another; *small: the 64-bit predicates. */
static nspp_status nspp_vor_sweep(nspp_voronoi *vd, int m, int n, int32_t xmin, int32_t xmax, int32_t ymin,
                                  int32_t ymax, nspp_rect bounds, int *merged, int *small);

/* events.c: the exact order of arcs x1's and x2's circle events (-1, 0, 1),
 * where their keys leave it open. Pure: it only reads, so the heap's values stay in
 * registers across the call. */
static VOR_PURE int nspp_vor_event_cmp_exact(const sweep *w, int x1, int x2);

/* clip.c: vertex positions and which lie inside, the edges clipped and
 * compacted, border points as vertices (their count in *n_border, their list in
 * u.x.border). p: the sites in sweep order; small: the sweep's span flag. */
static nspp_status nspp_vor_clip(nspp_voronoi *vd, const nspp_point *p, nspp_rect bounds, int merged, int small,
                                 int *n_border);

/* cells.c: border edges closing the cells and the cell lists; edge sites from
 * ranks to input indices. Nothing without NSPP_VORONOI_CELLS (the clipping writes input
 * indices then). */
#if NSPP_VORONOI_CELLS
static nspp_status nspp_vor_cells(nspp_voronoi *vd, const nspp_point *p, nspp_rect bounds, int nb, int n, int m);
static inline void nspp_vor_cells_none(nspp_voronoi *vd) /* no site: no cell */
{
    vd->cell_start[0] = 0;
}
#else
static inline nspp_status nspp_vor_cells(nspp_voronoi *vd, const nspp_point *p, nspp_rect bounds, int nb, int n,
                                         int m)
{
    (void)vd, (void)p, (void)bounds, (void)nb, (void)n, (void)m;
    return NSPP_OK;
}
static inline void nspp_vor_cells_none(nspp_voronoi *vd)
{
    (void)vd;
}
#endif

#endif /* NSPP_VORONOI_INTERNAL_H */
