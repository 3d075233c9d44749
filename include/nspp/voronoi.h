/// @file voronoi.h
/// Exact, fixed-memory Voronoi diagram of integer sites (the planner's Voronoi step):
/// Fortune's sweep, O(n log n), with every topological decision made by an exact integer
/// predicate, the result clipped to a bounds rectangle. How it is built, file by file,
/// and what each build switch below changes: docs/voronoi-internals.md.
///
/// Coordinate range (exact range): every site and bounds coordinate must lie in
/// [-NSPP_VORONOI_COORD_LIMIT, NSPP_VORONOI_COORD_LIMIT] and the sites' bounding box must
/// span at most NSPP_VORONOI_SPAN_LIMIT px in x and in y (NSPP_VORONOI_SPAN_MAX =
/// 1 048 575 by default, so 0 ... 1 048 575 is covered and so is any translate of it;
/// 1023 px with NSPP_VORONOI_INT128 0). Inside that range breakpoint order, circle-event
/// existence, event order against sites, and vertex coincidence are decided exactly
/// with 64- and 128-bit integer arithmetic (64-bit words only when the span is at most
/// 1023 px; portable C; `__int128` only as an identical speed path). Vertex positions
/// are float (output only).
///
/// Degenerate input (documented semantics):
/// - duplicate sites: the first occurrence owns the cell; `site_rep[i]` names it,
///   the duplicates have empty cells and `n_duplicates` counts them;
/// - all sites collinear: parallel edges (lines clipped to the bounds), no Voronoi
///   vertex inside; two sites give one edge;
/// - co-circular sites (square corners, points on a circle, lattices): a Voronoi vertex
///   of degree k > 3 is ONE vertex with k edges (never coincident vertices joined by
///   zero-length edges); the sweep merges them exactly.
/// - a Voronoi vertex lying exactly on the bounds is one vertex, flagged
///   NSPP_VORONOI_VERTEX_BORDER.
///
/// Memory: one `nspp_voronoi` holds the output and the sweep scratch, sized from
/// NSPP_MAX_SITES (config.h); NSPP_VORONOI_BYTES is its size: about 239 * N + 320
/// bytes with 16-bit indices (N = NSPP_MAX_SITES <= 5000): 92 136 bytes at N = 384,
/// 122 744 bytes at N = 512 (28 164 at N = 224 with NSPP_VORONOI_WIDE and
/// NSPP_VORONOI_CELLS 0, the firmware configuration). Stack: about 2 KB on a Cortex-M4F
/// (the deepest path is the multiword event comparison).
///
/// Time: O(n log n) expected (the beach line is a skip list whose heights are a fixed
/// hash of the arc index, so the result and the run time are deterministic); about
/// 2.2 million x86-64 instructions for 1000 uniform sites, clipping and cells included.
#ifndef NSPP_VORONOI_H
#define NSPP_VORONOI_H

#include <nspp/types.h>

/// @name Build switches
/// Each changes one thing and none changes the output: the same diagram bit for bit
/// (`make bench-voronoi-hash` builds each one flipped and compares the output).
/// NSPP_VORONOI_WIDE (config.h) only sets their defaults: 1 for a host, 0 for the
/// firmware (smaller, 32-bit arithmetic). Set any of them with -D to override.
/// @{

/// 128-bit and multiword predicates: 1 accepts sites spanning up to
/// NSPP_VORONOI_SPAN_MAX px; 0 compiles them out (flash) and limits the span to 1023 px,
/// where differences fit 32 bits and products one 32 x 32 -> 64 multiply.
#ifndef NSPP_VORONOI_INT128
#define NSPP_VORONOI_INT128 NSPP_VORONOI_WIDE
#endif
/// 64-bit sweep keys (event keys and site sort keys); 0: 32-bit keys, one compare on a
/// 32-bit core, 4 bytes per arc less of RAM. Needs spans <= 1023 px (NSPP_VORONOI_INT128 0).
#ifndef NSPP_VORONOI_KEY64
#define NSPP_VORONOI_KEY64 NSPP_VORONOI_INT128
#endif
/// Event-queue bands of parts of rows where sites are denser than 2 a row (many sites);
/// 0: whole rows only (a firmware's few sites).
#ifndef NSPP_VORONOI_ROW_PARTS
#define NSPP_VORONOI_ROW_PARTS NSPP_VORONOI_WIDE
#endif
/// Each beach-line arc keeps its site's position (one load less per predicate; 8 bytes
/// per arc, 16 per site); 0: looked up through the site index.
#ifndef NSPP_VORONOI_ARC_POS
#define NSPP_VORONOI_ARC_POS NSPP_VORONOI_WIDE
#endif
/// Each queued event keeps its circle's terms (4 int64, 64 bytes per site), so an exact
/// tie between two events needs no recomputation; 0: recomputed from the arcs.
#ifndef NSPP_VORONOI_TIE_CACHE
#define NSPP_VORONOI_TIE_CACHE NSPP_VORONOI_WIDE
#endif
/// A vertex gets its position when its event fires, from the kept terms (needs
/// NSPP_VORONOI_TIE_CACHE), and the clipping tests most vertices without their sites;
/// 0: positions from the sites after the sweep. The vertex's sites then need their own
/// array (8 bytes per vertex) instead of its output slot.
#ifndef NSPP_VORONOI_EVENT_VERTEX
#define NSPP_VORONOI_EVENT_VERTEX NSPP_VORONOI_TIE_CACHE
#endif
/// Small hot helpers inlined into their callers (speed); 0: kept out of line, and the
/// sweep's event handlers too (code size on the Cortex-M4F).
#ifndef NSPP_VORONOI_INLINE_HOT
#define NSPP_VORONOI_INLINE_HOT NSPP_VORONOI_WIDE
#endif
/// The 128-bit type is the compiler's `__int128` (a speed path, same results); 0: two
/// 64-bit words in portable C (every 32-bit target).
#ifndef NSPP_VORONOI_NATIVE_INT128
#if defined(__SIZEOF_INT128__)
#define NSPP_VORONOI_NATIVE_INT128 1
#else
#define NSPP_VORONOI_NATIVE_INT128 0
#endif
#endif
/// int64 -> float in one conversion (64-bit hosts); 0: in 32-bit parts, so no int64
/// conversion helper is linked on a 32-bit target (same results).
#ifndef NSPP_VORONOI_NATIVE_INT64
#if UINTPTR_MAX > 0xffffffffu
#define NSPP_VORONOI_NATIVE_INT64 1
#else
#define NSPP_VORONOI_NATIVE_INT64 0
#endif
#endif
/// Most event keys from one double evaluation (64-bit hosts with 64-bit keys); 0: from
/// the float estimate and the exact floor only (no double arithmetic).
#ifndef NSPP_VORONOI_DOUBLE_KEY
#define NSPP_VORONOI_DOUBLE_KEY (NSPP_VORONOI_KEY64 && NSPP_VORONOI_NATIVE_INT64)
#endif
/// Self-checks: 1 asserts (NSPP_ASSERT) every proved bound and every fast decision
/// against the exact one while it builds, and enables the test knobs
/// (nspp_voronoi_test_*); for a test build only, never shipped. 0: neither.
#ifndef NSPP_VORONOI_CHECKS
#define NSPP_VORONOI_CHECKS 0
#endif
/// @}

#if NSPP_VORONOI_INT128 && !NSPP_VORONOI_KEY64
#error "NSPP_VORONOI_INT128 needs NSPP_VORONOI_KEY64 (keys of spans above 1023 px take 45 bits)"
#endif
#if NSPP_VORONOI_EVENT_VERTEX && !NSPP_VORONOI_TIE_CACHE
#error "NSPP_VORONOI_EVENT_VERTEX places vertices from the terms NSPP_VORONOI_TIE_CACHE keeps"
#endif
#if NSPP_VORONOI_DOUBLE_KEY && !(NSPP_VORONOI_KEY64 && NSPP_VORONOI_NATIVE_INT64)
#error "NSPP_VORONOI_DOUBLE_KEY needs NSPP_VORONOI_KEY64 and NSPP_VORONOI_NATIVE_INT64"
#endif

/// Largest |coordinate| of a site or a bounds side (px): 2^24 - 1, so every coordinate
/// is exact in float and output positions keep a resolution of 1 px or better (at 2^30
/// a float step is 64 px: a small box's sides would be one float). Beyond it:
/// NSPP_ERR_RANGE.
#define NSPP_VORONOI_COORD_LIMIT 16777215
/// Largest extent (max - min) of the sites in x and in y (px): 2^20 - 1.
#define NSPP_VORONOI_SPAN_MAX 1048575
/// Largest extent of the sites this build accepts: NSPP_VORONOI_SPAN_MAX, or 1023 px
/// with NSPP_VORONOI_INT128 0 (the firmware: NSPP_VORONOI_WIDE 0).
#if NSPP_VORONOI_INT128
#define NSPP_VORONOI_SPAN_LIMIT NSPP_VORONOI_SPAN_MAX
#else
#define NSPP_VORONOI_SPAN_LIMIT 1023
#endif

/// Index type of sites, vertices and edges: 16 bit when NSPP_MAX_SITES allows.
#if NSPP_MAX_SITES <= 5000
typedef int16_t nspp_vor_index;
#else
typedef int32_t nspp_vor_index;
#endif

/// No index (an absent site, vertex or edge).
#define NSPP_VORONOI_NONE (-1)

/// Vertex capacity: interior Voronoi vertices plus clipped endpoints plus the 4 bounds
/// corners never exceed 2n + 2 (Euler's formula on the clipped planar graph).
#define NSPP_VORONOI_MAX_VERTICES (2 * NSPP_MAX_SITES + 4)
/// Edge capacity: Voronoi edges plus border edges never exceed 3n + 1 (and the sweep
/// creates at most 3n edges before clipping).
#define NSPP_VORONOI_MAX_EDGES (3 * NSPP_MAX_SITES + 4)
/// Cell-list capacity: each Voronoi edge is in two cells, each border edge in one.
#define NSPP_VORONOI_MAX_CELL_ENTRIES (6 * NSPP_MAX_SITES + 4)

/// Vertex flag: the vertex lies on the bounds (a clipped edge end, a corner, or a
/// Voronoi vertex exactly on the bounds).
#define NSPP_VORONOI_VERTEX_BORDER 1u
/// Vertex flag: one of the 4 corners of the bounds.
#define NSPP_VORONOI_VERTEX_CORNER 2u

/// One edge. Voronoi edges (index < n_edges) separate site[0] and site[1] and run from
/// vertex[0] to vertex[1] (both always valid after clipping). Border edges (index
/// n_edges ... n_edges + n_border_edges - 1) run along the bounds; site[0] is the
/// cell they close, site[1] is NSPP_VORONOI_NONE.
typedef struct nspp_voronoi_edge {
    nspp_vor_index site[2];   ///< the two sites (input indices) this edge separates
    nspp_vor_index vertex[2]; ///< its endpoints (indices into `vertices`)
} nspp_voronoi_edge;

/// @cond internal
/* Bytes of the scratch area (its layout: src/voronoi_internal.h, which asserts that it
 * is exactly this size). Only the counts and sizes live here, so that the caller can own
 * the storage; the offsets follow the layout's members in order, each rounded up to its
 * alignment (NSPP_VORONOI_AT_). */
#define NSPP_VORONOI_IB_ ((long)sizeof(nspp_vor_index))
#define NSPP_VORONOI_KB_ (NSPP_VORONOI_KEY64 ? 8L : 4L) /* a key */
#define NSPP_VORONOI_N_ ((long)NSPP_MAX_SITES)
#define NSPP_VORONOI_ARCS_ (2L * NSPP_MAX_SITES)
#define NSPP_VORONOI_AT_(x, a) (((x) + (a) - 1) / (a) * (a))
/* Beach-line search hints (x buckets, about sqrt(n) / 2 in use). */
#define NSPP_VORONOI_HINTS (NSPP_MAX_SITES <= 4096 ? 64 : 512)
/* Skip-list levels for 2 NSPP_MAX_SITES arcs at 1 in 8 per level, and towers (arcs of
 * height 3 or more) for twice the expected 1 in 64. */
#define NSPP_VORONOI_SKIP_LEVELS_ (2L * NSPP_MAX_SITES <= 512 ? 4 : 2L * NSPP_MAX_SITES <= 32768 ? 6 : 8)
#define NSPP_VORONOI_SKIP_TOWERS_ (2 * NSPP_MAX_SITES / 32 + 2)
/* One arc: 8 indices, and its site's position (4-byte aligned) with NSPP_VORONOI_ARC_POS. */
#define NSPP_VORONOI_ARC_BYTES_ (8 * NSPP_VORONOI_IB_ + (NSPP_VORONOI_ARC_POS ? 8 : 0))
#define NSPP_VORONOI_ARC_ALIGN_ (NSPP_VORONOI_ARC_POS ? 4L : NSPP_VORONOI_IB_)
/* The vertex's sites and tag in an array of their own (NSPP_VORONOI_EVENT_VERTEX: the
 * vertex slot holds its position during the sweep; 32-bit indices: they do not fit it). */
#define NSPP_VORONOI_VTRIPLE_ (NSPP_VORONOI_EVENT_VERTEX || NSPP_MAX_SITES > 5000)
/* The sweep: order, arcs, skip-list towers, heap keys and arcs, waiting keys, band
 * links and heads, event terms, vertex links, hints, vertex sites. */
#define NSPP_VORONOI_S1_                                                                          \
    (NSPP_VORONOI_AT_(NSPP_VORONOI_IB_ * NSPP_VORONOI_N_, NSPP_VORONOI_ARC_ALIGN_) +              \
     NSPP_VORONOI_ARCS_ * NSPP_VORONOI_ARC_BYTES_ +                                               \
     NSPP_VORONOI_IB_ * (2L * NSPP_VORONOI_SKIP_TOWERS_ * (NSPP_VORONOI_SKIP_LEVELS_ - 2) + NSPP_VORONOI_SKIP_TOWERS_))
#define NSPP_VORONOI_S2_                                                                          \
    (NSPP_VORONOI_AT_(NSPP_VORONOI_AT_(NSPP_VORONOI_S1_, NSPP_VORONOI_KB_) +                      \
                          NSPP_VORONOI_ARCS_ * (NSPP_VORONOI_KB_ + NSPP_VORONOI_IB_),             \
                      NSPP_VORONOI_KB_) +                                                         \
     NSPP_VORONOI_ARCS_ * NSPP_VORONOI_KB_ + NSPP_VORONOI_IB_ * (3 * NSPP_VORONOI_ARCS_ + 2))
#define NSPP_VORONOI_SWEEP_BYTES_                                                                 \
    ((NSPP_VORONOI_TIE_CACHE ? NSPP_VORONOI_AT_(NSPP_VORONOI_S2_, 8) + 32 * NSPP_VORONOI_ARCS_ : NSPP_VORONOI_S2_) + \
     NSPP_VORONOI_IB_ * (NSPP_VORONOI_MAX_VERTICES + NSPP_VORONOI_HINTS +                         \
                         (NSPP_VORONOI_VTRIPLE_ ? 4L * NSPP_VORONOI_MAX_VERTICES : 0)))
/* The sort: keys and indices twice, one digit's 257 counts. */
#define NSPP_VORONOI_SORT_BYTES_ (NSPP_VORONOI_N_ * (2 * NSPP_VORONOI_KB_ + 2 * NSPP_VORONOI_IB_) + 257 * NSPP_VORONOI_IB_)
#define NSPP_VORONOI_CLIP_BYTES_ \
    (NSPP_VORONOI_MAX_VERTICES * (8 + 4 * NSPP_VORONOI_IB_) + NSPP_VORONOI_IB_ * (NSPP_VORONOI_MAX_VERTICES + 1))
#define NSPP_VORONOI_CELL_BYTES_                                                                  \
    (NSPP_VORONOI_CELLS ? NSPP_VORONOI_IB_ * (4L * NSPP_VORONOI_MAX_CELL_ENTRIES + NSPP_VORONOI_MAX_VERTICES + \
                                              NSPP_VORONOI_N_ + 1)                                \
                        : 0)
#define NSPP_VORONOI_MAX2_(a, b) ((a) > (b) ? (a) : (b))
/* Alignment of the scratch: 8 when it holds 64-bit keys or terms, else 4. */
#if NSPP_VORONOI_KEY64 || NSPP_VORONOI_TIE_CACHE
typedef uint64_t nspp_voronoi_align_;
#else
typedef uint32_t nspp_voronoi_align_;
#endif
#define NSPP_VORONOI_UA_ ((long)sizeof(nspp_voronoi_align_))
/* The sites in sweep order and their input indices, then the phases' overlaid scratch
 * (where the cell lists end up). */
#define NSPP_VORONOI_SITES_BYTES_ NSPP_VORONOI_AT_(NSPP_VORONOI_N_ * (8 + NSPP_VORONOI_IB_), NSPP_VORONOI_UA_)
#define NSPP_VORONOI_SCRATCH_BYTES                                                                \
    (NSPP_VORONOI_SITES_BYTES_ +                                                                  \
     NSPP_VORONOI_AT_(NSPP_VORONOI_MAX2_(NSPP_VORONOI_MAX2_(NSPP_VORONOI_SWEEP_BYTES_, NSPP_VORONOI_SORT_BYTES_), \
                                         NSPP_VORONOI_MAX2_(NSPP_VORONOI_CLIP_BYTES_, NSPP_VORONOI_CELL_BYTES_)), \
                      NSPP_VORONOI_UA_))
/// @endcond

/// Voronoi diagram and its workspace. Public read interface (valid after a
/// successful nspp_voronoi_build; untouched when the input is rejected with
/// NSPP_ERR_INVALID, NSPP_ERR_RANGE or NSPP_ERR_CAPACITY for n; partial after an
/// internal capacity error, which Euler's bounds rule out):
/// - `n_sites`, `site_rep[i]` (i itself, or the earlier site with the same position),
///   `n_duplicates`;
/// - `n_vertices`, `vertices[v]` (px, float), `vertex_flags[v]` (NSPP_VORONOI_VERTEX_*);
/// - `n_edges` Voronoi edges then `n_border_edges` border edges in `edges[]` (0 border
///   edges and no corner vertices with NSPP_VORONOI_CELLS 0, config.h);
/// - cell of site i: `NSPP_VORONOI_CELL_EDGES(vd)[cell_start[i] ... cell_start[i + 1] - 1]`
///   (or nspp_voronoi_cell), edge indices
///   ordered counter-clockwise in a y-up frame (clockwise on a y-down screen) around the
///   site, consecutive edges sharing a vertex, closed by border edges; empty for
///   duplicates.
/// `scratch_` is the build's working memory (and holds the cell lists): opaque.
typedef struct nspp_voronoi {
    int n_sites;
    int n_duplicates;
    int n_vertices;
    int n_edges;
    int n_border_edges;
    nspp_vec vertices[NSPP_VORONOI_MAX_VERTICES];
    uint8_t vertex_flags[NSPP_VORONOI_MAX_VERTICES];
    nspp_voronoi_edge edges[NSPP_VORONOI_MAX_EDGES];
    nspp_vor_index site_rep[NSPP_MAX_SITES];
#if NSPP_VORONOI_CELLS
    nspp_vor_index cell_start[NSPP_MAX_SITES + 1];
#endif
    union {
        nspp_voronoi_align_ align_; /* the scratch's widest element */
        unsigned char bytes_[NSPP_VORONOI_SCRATCH_BYTES];
    } scratch_;
} nspp_voronoi;

/// The diagram's scratch area: NSPP_VORONOI_SCRATCH_BYTES bytes, aligned for its widest
/// element (4 or 8 bytes). Between builds it is free, so a caller may lend it to other
/// work while no build runs (the planner: the cost-to-go's heap, roadmap.h); the next
/// build overwrites it, and the cell lists of the last build (nspp_voronoi_cell) live in
/// it, so such use ends them. O(1).
static inline void *nspp_voronoi_scratch(nspp_voronoi *vd)
{
    return vd->scratch_.bytes_;
}

/// Bytes of one nspp_voronoi (output plus scratch) at the configured NSPP_MAX_SITES.
#define NSPP_VORONOI_BYTES (sizeof(nspp_voronoi))

#if NSPP_VORONOI_CELLS
/// Cell edges of site i, read through the public interface (the cell lists are in the
/// scratch once the build is done, after the sites).
#define NSPP_VORONOI_CELL_EDGES(vd) \
    ((const nspp_vor_index *)(const void *)((vd)->scratch_.bytes_ + NSPP_VORONOI_SITES_BYTES_))
#endif

/// Build the Voronoi diagram of `sites[0 .. n-1]` (px, integer) clipped to `bounds`.
/// O(n log n) time, no allocation; `vd` is overwritten (previous contents lost).
/// Deterministic: the same input gives the same output bit for bit.
/// @param vd     caller-owned workspace and result (NSPP_VORONOI_BYTES bytes)
/// @param sites  n integer sites, each inside the closed `bounds`
/// @param n      0 ... NSPP_MAX_SITES (0 gives an empty diagram, 1 a single box cell)
/// @param bounds clip rectangle, x0 < x1 and y0 < y1
/// @return NSPP_OK; NSPP_ERR_CAPACITY when n > NSPP_MAX_SITES (or, never expected, a
///   bound is reached); NSPP_ERR_RANGE when a site or a bounds coordinate is beyond
///   the exact range (see the file comment); NSPP_ERR_INVALID when n < 0, bounds are empty, or a site lies
///   outside bounds. NULL pointers are NSPP_ASSERT failures.
nspp_status nspp_voronoi_build(nspp_voronoi *vd, const nspp_point *sites, int n, nspp_rect bounds);

#if NSPP_VORONOI_CELLS
/// Edge indices of site i's cell: writes a pointer to the first one and returns the count
/// (0 for a duplicate). i in 0 ... vd->n_sites - 1. Only with NSPP_VORONOI_CELLS (config.h).
int nspp_voronoi_cell(const nspp_voronoi *vd, int i, const nspp_vor_index **edges);
#endif

#endif /* NSPP_VORONOI_H */
