/// @file voronoi.h
/// Exact, fixed-memory Voronoi diagram of integer sites (DESIGN.md step 4): Fortune's
/// sweep, O(n log n), with every topological decision made by an exact integer
/// predicate, the result clipped to a bounds rectangle.
///
/// Coordinate range (exact range): every site and bounds coordinate must lie in
/// [-NSPP_VORONOI_COORD_LIMIT, NSPP_VORONOI_COORD_LIMIT] and the sites' bounding box must
/// span at most NSPP_VORONOI_SPAN_MAX px in x and in y (so 0 ... 1 048 575 is covered,
/// and so is any translate of it; with NSPP_VORONOI_WIDE == 0 the span limit is
/// NSPP_VORONOI_SPAN_LIMIT = 1023 px). Inside that range breakpoint order, circle-event
/// existence, event order against sites, and vertex coincidence are decided exactly
/// with 64- and 128-bit integer arithmetic (64-bit words only when the span is at most
/// 1023 px; portable C; `__int128` only as an identical
/// speed path). Vertex positions are float (output only).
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

/// Largest |coordinate| of a site or a bounds side (px): 2^24 - 1, so every coordinate
/// is exact in float and output positions keep a resolution of 1 px or better (at 2^30
/// a float step is 64 px: a small box's sides would be one float). Beyond it:
/// NSPP_ERR_RANGE.
#define NSPP_VORONOI_COORD_LIMIT 16777215
/// Largest extent (max - min) of the sites in x and in y (px): 2^20 - 1.
#define NSPP_VORONOI_SPAN_MAX 1048575
/// Largest extent of the sites this build accepts: NSPP_VORONOI_SPAN_MAX, or 1023 px
/// when NSPP_VORONOI_WIDE is 0 (config.h; firmware builds without the wide arithmetic).
#if NSPP_VORONOI_WIDE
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

/// Beach-line search hints (x buckets, about sqrt(n) / 2 in use): part of the workspace.
#define NSPP_VORONOI_HINTS (NSPP_MAX_SITES <= 4096 ? 64 : 512)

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

/// @cond internal: sweep scratch (beach-line arc nodes and event heap).
/* A vertex's sites in their own array (wide builds: the vertex slot gets its position
 * during the sweep; 32-bit indices: they do not fit the slot), else in the slot. */
#define NSPP_VORONOI_VTRIPLE_ (NSPP_VORONOI_WIDE || NSPP_MAX_SITES > 5000)
/* Skip-list levels for 2 NSPP_MAX_SITES arcs at 1 in 8 per level, and towers (arcs of
 * height 3 or more) for twice the expected 1 in 64 (src/voronoi.c). */
#define NSPP_VORONOI_SKIP_LEVELS_ (2L * NSPP_MAX_SITES <= 512 ? 4 : 2L * NSPP_MAX_SITES <= 32768 ? 6 : 8)
#define NSPP_VORONOI_SKIP_TOWERS_ (2 * NSPP_MAX_SITES / 32 + 2)
typedef struct nspp_voronoi_arc_ {
    nspp_vor_index site;     /* site of this arc */
    nspp_vor_index prev, next; /* beach-line order: level 1 of a skip list */
    nspp_vor_index prev2, next2, tower; /* level 2, levels 3 ... (src/voronoi.c) */
    nspp_vor_index bp;       /* edge*2+slot traced by the breakpoint left of this arc */
    nspp_vor_index heap;     /* position in the event heap, -1 when no event */
#if NSPP_VORONOI_WIDE
    nspp_point pt;           /* the site's position (host builds: no lookup per test) */
#endif
} nspp_voronoi_arc_;
typedef struct nspp_voronoi_border_ {
    float x, y;              /* position on the bounds */
    nspp_vor_index vertex;   /* the vertex there (NONE until created) */
    nspp_vor_index after;    /* site whose cell follows it along the perimeter */
    nspp_vor_index before;   /* site whose cell precedes it */
    uint8_t side;            /* 0: y = y0, 1: x = x1, 2: y = y1, 3: x = x0 (exact) */
    uint8_t corner;          /* exactly the side's start corner */
} nspp_voronoi_border_;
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
/// Everything else is scratch.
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
    /* Scratch: the distinct sites in sweep order, which the build works in (memory
     * order follows the sweep), and the input index of each. */
    nspp_point sweep_xy[NSPP_MAX_SITES];
    nspp_vor_index sweep_site[NSPP_MAX_SITES];
#if NSPP_VORONOI_CELLS
    nspp_vor_index cell_start[NSPP_MAX_SITES + 1];
#endif
    /* Sweep scratch, overlaid by the cell lists once the sweep is done. */
    union {
        struct {
            nspp_vor_index order[NSPP_MAX_SITES];           /* sites by (y, x) */
            nspp_voronoi_arc_ arcs[2 * NSPP_MAX_SITES];
            /* beach-line skip list: levels 3 ... of the arcs that reach them */
            nspp_vor_index tprev[NSPP_VORONOI_SKIP_TOWERS_][NSPP_VORONOI_SKIP_LEVELS_ - 2];
            nspp_vor_index tnext[NSPP_VORONOI_SKIP_TOWERS_][NSPP_VORONOI_SKIP_LEVELS_ - 2];
            nspp_vor_index theight[NSPP_VORONOI_SKIP_TOWERS_];
#if NSPP_VORONOI_WIDE
            uint64_t hkey[2 * NSPP_MAX_SITES]; /* event heap: keys (src/voronoi.c) */
#else
            uint32_t hkey[2 * NSPP_MAX_SITES]; /* spans <= 1023: 32-bit keys */
#endif
            nspp_vor_index harc[2 * NSPP_MAX_SITES]; /* event heap: the arc of each key */
            /* events of later rows wait in per-row-band lists (src/voronoi.c) */
#if NSPP_VORONOI_WIDE
            uint64_t akey[2 * NSPP_MAX_SITES]; /* key of a waiting arc's event */
#else
            uint32_t akey[2 * NSPP_MAX_SITES];
#endif
            nspp_vor_index bnext[2 * NSPP_MAX_SITES], bprev[2 * NSPP_MAX_SITES]; /* band list links */
            nspp_vor_index bhead[2 * NSPP_MAX_SITES + 2]; /* first waiting arc of each band */
#if NSPP_VORONOI_WIDE
            int64_t eterm[2 * NSPP_MAX_SITES][4]; /* each queued event's circle terms, for exact ties */
#endif
            nspp_vor_index vparent[NSPP_VORONOI_MAX_VERTICES]; /* merged vertices */
            nspp_vor_index hint[NSPP_VORONOI_HINTS]; /* per x bucket: arc of its last site */
#if NSPP_VORONOI_VTRIPLE_
            nspp_vor_index vtriple[NSPP_VORONOI_MAX_VERTICES][4]; /* defining sites, tag */
#endif
        } s;
        struct {
#if NSPP_VORONOI_WIDE
            uint64_t key[NSPP_MAX_SITES], key2[NSPP_MAX_SITES]; /* site sort: (y, x) */
#else
            uint32_t key[NSPP_MAX_SITES], key2[NSPP_MAX_SITES]; /* spans <= 1023: 20 bits */
#endif
            nspp_vor_index idx[NSPP_MAX_SITES], idx2[NSPP_MAX_SITES];
        } r;
        struct {
            nspp_voronoi_border_ border[NSPP_VORONOI_MAX_VERTICES];
            nspp_vor_index remap[NSPP_VORONOI_MAX_VERTICES + 1]; /* from index NONE on */
        } x;
#if NSPP_VORONOI_CELLS
        struct {
            nspp_vor_index cell_edges[NSPP_VORONOI_MAX_CELL_ENTRIES];
            /* cell walk scratch (src/voronoi.c): the entries per rank (edge, the vertices
             * it is entered and left at), the entry entered at a vertex, rank starts */
            nspp_vor_index ce[NSPP_VORONOI_MAX_CELL_ENTRIES];
            nspp_vor_index from[NSPP_VORONOI_MAX_CELL_ENTRIES], to[NSPP_VORONOI_MAX_CELL_ENTRIES];
            nspp_vor_index at[NSPP_VORONOI_MAX_VERTICES];
            nspp_vor_index rstart[NSPP_MAX_SITES + 1];
        } c;
#endif
    } u;
} nspp_voronoi;

/// Bytes of one nspp_voronoi (output plus scratch) at the configured NSPP_MAX_SITES.
#define NSPP_VORONOI_BYTES (sizeof(nspp_voronoi))

#if NSPP_VORONOI_CELLS
/// Cell edges of site i, read through the public interface.
#define NSPP_VORONOI_CELL_EDGES(vd) ((vd)->u.c.cell_edges)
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
