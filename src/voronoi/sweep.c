/* The sweep (see internal.h and docs/voronoi-internals.md): Fortune's sweep line
 * moves towards +y over the sites in (y, x) order, as ranks into the distinct sites in
 * that order. The beach line is a skip list of arcs (heights from a hash of the arc
 * index, so deterministic) over their doubly linked list, searched from a per-x-bucket
 * hint first. A site event splits the arc above it; a circle event removes an arc and
 * makes a vertex, merged exactly with a coincident one (degree > 3). Circle events wait
 * in a binary heap of keys with back-pointers (one event per arc, updated or removed in
 * O(log n)) that holds only the row bands the sweep has reached; later events wait
 * unordered in one list per band (see "event queue").
 *
 * Exactness (site span <= 2^20 - 1):
 * - breakpoint order at a site event: a degree-3 polynomial in 64-bit integers
 *   (right_of);
 * - three arcs converge: orientation (converge);
 * - a circle event against a site: y_e is irrational; its exact floor is found with
 *   exact comparisons (q >= e^2) where the float estimate is near an integer
 *   (event_floor). A site at integer y goes first when y <= floor(y_e), which is exactly
 *   the order Fortune needs (a circle event at exactly y may go either side of a site
 *   at y);
 * - two circle events: the keys, or the exact order (events.c) when they are
 *   too close to tell;
 * - coincident vertices: in-circle == 0 (incircle). */
#include <limits.h>
#include <math.h>

#include "internal.h"

#if NSPP_VORONOI_CHECKS
int nspp_voronoi_test_no_hints, nspp_voronoi_test_max_height, nspp_voronoi_test_towers;
long nspp_voronoi_test_find_steps;
#endif

/* Sign of the in-circle determinant: > 0 when d is strictly inside the circle through
 * a, b, c taken with cross(b - a, c - a) > 0 (and < 0 outside); 0 when co-circular. */
static int incircle(int small, nspp_point a, nspp_point b, nspp_point c, nspp_point d)
{
    small = small || !NSPP_VORONOI_INT128;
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
static HOT_INLINE int right_of(nspp_point s, nspp_point a, nspp_point b)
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


/* ------------------------------------------------------------------ vertices */

/* A new vertex's sites and tag (vt_get), and whether vertex v may be at the current
 * event's point: its tag is the event's, or either is after the last site (different
 * exact floors cannot coincide, and a vertex merged into another has its tag). Tested
 * before the root is looked up: few pass. */
#if NSPP_VORONOI_VTRIPLE_
static void vt_set(sweep *w, int v, int a, int b, int c, uint16_t tag)
{
    VOR_SCRATCH(w->vd)->u.s.vtriple[v][0] = (vidx)a;
    VOR_SCRATCH(w->vd)->u.s.vtriple[v][1] = (vidx)b;
    VOR_SCRATCH(w->vd)->u.s.vtriple[v][2] = (vidx)c;
    VOR_SCRATCH(w->vd)->u.s.vtriple[v][3] = (vidx)tag;
}
static ALWAYS_INLINE int vertex_may_be_at(const nspp_voronoi *vd, int v, uint16_t tag)
{
    const uint16_t tv = (uint16_t)VOR_CSCRATCH(vd)->u.s.vtriple[v][3];
    return tag == 0xffffu || tv == 0xffffu || tv == tag;
}
#else
static void vt_set(sweep *w, int v, int a, int b, int c, uint16_t tag)
{
    const vidx t[4] = {(vidx)a, (vidx)b, (vidx)c, (vidx)tag};
    _Static_assert(sizeof t <= sizeof(nspp_vec), "triple and tag fit in a vertex slot");
    memcpy(&w->vd->vertices[v], t, sizeof t);
}
static ALWAYS_INLINE int vertex_may_be_at(const nspp_voronoi *vd, int v, uint16_t tag)
{
    vidx t[4];
    memcpy(t, &vd->vertices[v], 4 * sizeof(vidx));
    const uint16_t tv = (uint16_t)t[3];
    return tag == 0xffffu || tv == 0xffffu || tv == tag;
}
#endif

/* A new vertex's position from its event's kept circle, as the clipping would compute
 * it from its sites, and the mark of a vertex merged into another: a NaN x, never
 * clearly inside, so the clipping looks at it (NSPP_VORONOI_EVENT_VERTEX; otherwise
 * positions come after the sweep). */
#if NSPP_VORONOI_EVENT_VERTEX
static inline void vertex_at_event(sweep *w, int v, int x, nspp_point pa)
{
    nspp_voronoi *vd = w->vd;
    const int64_t *t = VOR_SCRATCH(vd)->u.s.eterm[x];
    const float d = fl_cross(t[2]);
    vd->vertices[v].x = fl32((int64_t)pa.x - w->bx0) + fl64(t[0]) / d;
    vd->vertices[v].y = fl32((int64_t)pa.y - w->by0) + fl64(t[1]) / d;
}
static inline void vertex_mark_merged(nspp_voronoi *vd, int v)
{
    vd->vertices[v].x = NAN;
}
#else
static inline void vertex_at_event(sweep *w, int v, int x, nspp_point pa)
{
    (void)w, (void)v, (void)x, (void)pa;
}
static inline void vertex_mark_merged(nspp_voronoi *vd, int v)
{
    (void)vd, (void)v;
}
#endif

/* Vertex v coincides with the circle through its own sites and site s. */
static int vertex_on_circle(const sweep *w, int v, int s)
{
    vidx t[4];
    vt_get(w->vd, v, t);
    return incircle(SWEEP_SMALL(w), w->p[t[0]], w->p[t[1]], w->p[t[2]], w->p[s]) == 0;
}

/* ------------------------------------------------------------------ event keys */

static int reaches(int small, uint64_t q64, vw_i128 q, int64_t ny, int64_t d, int64_t m)
{
    small = small || !NSPP_VORONOI_INT128;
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
    small = small || !NSPP_VORONOI_INT128;
    const float fx = fl64(nx), fy = fl64(ny), fd = fl_cross(d);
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
    /* The float shortcut against the exact comparisons, and the 64-bit test against the
     * 128-bit one. */
    VOR_CHECK(reaches(small, q64, q, ny, d, k) && (k >= lim || !reaches(small, q64, q, ny, d, k + 1)));
    if (NSPP_VORONOI_CHECKS && NSPP_VORONOI_INT128 && small) {
        const vw_i128 qw = vw_add(vw_mul(nx, nx), vw_mul(ny, ny));
        VOR_CHECK(reaches(0, 0, qw, ny, d, k) && (k >= lim || !reaches(0, 0, qw, ny, d, k + 1)));
    }
    if (k >= lim)
        return lim;
    /* frac = (ny + sqrt(q) - k d) / d = (q - e^2) / ((sqrt(q) + e) d), e = k d - ny. */
    const int64_t e = mul_small(k, d) - ny; /* narrow: k <= S + 1, d < 2^22 */
    if (e <= 0) {
        *frac = (sq - fl64(e)) / fd; /* > 0: q > 0 for three distinct sites */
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
        *frac = r / ((sq + fl64(e)) * fd);
    }
    return k;
}

/* The circle of arc x's event is kept when it is scheduled (NSPP_VORONOI_TIE_CACHE),
 * for exact ties (nspp_vor_event_cmp_exact). */
#if NSPP_VORONOI_TIE_CACHE
static inline void event_keep(const sweep *w, int x, int64_t nx, int64_t ny, int64_t d, int64_t ay)
{
    int64_t *kept = VOR_SCRATCH(w->vd)->u.s.eterm[x];
    kept[0] = nx;
    kept[1] = ny;
    kept[2] = d;
    kept[3] = ay;
}
#else
static inline void event_keep(const sweep *w, int x, int64_t nx, int64_t ny, int64_t d, int64_t ay)
{
    (void)w, (void)x, (void)nx, (void)ny, (void)d, (void)ay;
}
#endif

#if NSPP_VORONOI_DOUBLE_KEY
/* The floor found from the double evaluation is the exact one (NSPP_VORONOI_CHECKS). */
static int double_key_exact(const sweep *w, int64_t nx, int64_t ny, int64_t d, int64_t lim, uint64_t u)
{
    float frac;
    int whole;
    return event_floor(SWEEP_SMALL(w), nx, ny, d, lim, &frac, &whole) == (int64_t)(u >> KEY_BITS) && !whole;
}

#define DKEY_MARGIN 4
/* Most keys from one double evaluation: y_e - a.y = f < lim <= 2^20 + 1 within 8
 * roundings of 2^-53 (no cancellation, as in event_floor): within 2^-29 px, 1/32 of a
 * key unit. A fraction in key units at least DKEY_MARGIN from the row's ends has the
 * exact floor, is no whole y_e, and is within 2 units of the true one. 0: the others
 * (event_floor decides). */
static ALWAYS_INLINE int event_key_double(const sweep *w, int64_t nx, int64_t ny, int64_t d, int64_t lim,
                                          int64_t ay, hkey *key)
{
    const double fx = (double)nx, fy = (double)ny, fd = (double)d;
    const double sq = sqrt(fx * fx + fy * fy);
    const double f = fy >= 0.0 ? (fy + sq) / fd : (fx * fx) / ((sq - fy) * fd);
    if (f < (double)(int32_t)lim) { /* lim <= 2^20 + 1 */
        const uint64_t u = (uint64_t)(int64_t)(f * (double)KEY_ONE), fb = u & (KEY_ONE - 1); /* < 2^45 */
        if (fb >= DKEY_MARGIN && fb < KEY_ONE - DKEY_MARGIN) {
            VOR_CHECK(double_key_exact(w, nx, ny, d, lim, u));
            *key = (hkey)((uint64_t)ay * KEY_ONE + u);
            return 1;
        }
    }
    return 0;
}
#else
static inline int event_key_double(const sweep *w, int64_t nx, int64_t ny, int64_t d, int64_t lim, int64_t ay,
                                   hkey *key)
{
    (void)w, (void)nx, (void)ny, (void)d, (void)lim, (void)ay, (void)key;
    return 0;
}
#endif

/* Key of the circle event where arc x (between its neighbours) vanishes; 0 when it has
 * none (an end of the beach line, the same site on both sides, or diverging
 * breakpoints). */
static int event_key(const sweep *w, int x, hkey *key, int keep)
{
    const vor_arc *A = VOR_SCRATCH(w->vd)->u.s.arcs;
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
    if (keep) /* the circle for exact ties (event_cmp_exact) */
        event_keep(w, x, nx, ny, d, a.y);
    if (event_key_double(w, nx, ny, d, lim, ay, key))
        return 1;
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

/* ------------------------------------------------------------------ event queue */

/* The heap holds only the events of the row bands up to w->band; each later band keeps
 * its events in an unordered list (up to 2 n + 1 bands over the sites' rows, or parts of
 * rows, a few events each), joining the heap when the sweep reaches the band. Most
 * events are scheduled and cancelled while they wait: O(1) each, no comparison. Row
 * bands follow the exact floors of the keys, so every event of a later band is after
 * every event in the heap and the heap's first is the first of all, as with one heap
 * over everything (parts of rows: see band_set); the heap keeps the worst case at
 * O(log n) per event. Keys and arcs are two arrays, with a back-pointer in each arc. */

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

static ALWAYS_INLINE void heap_place(sweep *w, int pos, hkey k, int arc)
{
    VOR_SCRATCH(w->vd)->u.s.hkey[pos] = k;
    VOR_SCRATCH(w->vd)->u.s.harc[pos] = (vidx)arc;
    VOR_SCRATCH(w->vd)->u.s.arcs[arc].heap = (vidx)pos;
}

static inline void heap_up(sweep *w, int pos)
{
    const hkey *hk = VOR_SCRATCH(w->vd)->u.s.hkey;
    const vidx *ha = VOR_SCRATCH(w->vd)->u.s.harc;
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

static HOT_INLINE void heap_down(sweep *w, int pos)
{
    const hkey *hk = VOR_SCRATCH(w->vd)->u.s.hkey;
    const vidx *ha = VOR_SCRATCH(w->vd)->u.s.harc;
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

static inline void heap_add(sweep *w, int x, hkey key)
{
    const int at = w->n_heap++;
    VOR_SCRATCH(w->vd)->u.s.hkey[at] = key;
    VOR_SCRATCH(w->vd)->u.s.harc[at] = (vidx)x;
    heap_up(w, at);
}

/* The heap's first event goes (the circle event being processed): the last entry
 * takes its place and sifts down. Its arc's heap field is left to the caller, which
 * deletes the arc (arc_delete marks it dead). */
static void heap_pop(sweep *w)
{
    nspp_voronoi *vd = w->vd;
    const int n = --w->n_heap;
    if (n > 0) {
        VOR_SCRATCH(vd)->u.s.hkey[0] = VOR_SCRATCH(vd)->u.s.hkey[n];
        VOR_SCRATCH(vd)->u.s.harc[0] = VOR_SCRATCH(vd)->u.s.harc[n];
        heap_down(w, 0);
    }
}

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
static HOT_INLINE void band_join(sweep *w)
{
    nspp_voronoi *vd = w->vd;
    const int b = w->band + 1;
    band_set(w, b);
    for (int x = VOR_SCRATCH(vd)->u.s.bhead[b]; x >= 0;) {
        const int nx = VOR_SCRATCH(vd)->u.s.bnext[x];
        heap_add(w, x, VOR_SCRATCH(vd)->u.s.akey[x]);
        w->n_waiting--;
        x = nx;
    }
    VOR_SCRATCH(vd)->u.s.bhead[b] = NONE;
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
            c = nspp_vor_event_cmp_exact(w, a, b);
        if (NSPP_VORONOI_CHECKS) {
            /* The key rules against the exact order (for two events whose arcs still
             * have the neighbours their keys were computed with). */
            hkey fa2, fb2;
            if (event_key(w, a, &fa2, 0) && fa2 == ka && event_key(w, b, &fb2, 0) && fb2 == kb)
                NSPP_ASSERT(c == nspp_vor_event_cmp_exact(w, a, b));
        }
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
        c = nspp_vor_event_cmp_exact(w, a, b);
    }
    return c < 0 || (c == 0 && a < b);
}

static void event_remove(sweep *w, int arc)
{
    vor_arc *A = VOR_SCRATCH(w->vd)->u.s.arcs;
    const int pos = A[arc].heap;
    if (pos < 0)
        return;
    A[arc].heap = NONE;
    w->n_heap--;
    if (pos == w->n_heap)
        return;
    /* Floyd: walk the hole down to a leaf (one comparison per level), put the last
     * entry there and sift it up. */
    const hkey *hk = VOR_SCRATCH(w->vd)->u.s.hkey;
    const vidx *ha = VOR_SCRATCH(w->vd)->u.s.harc;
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

/* The band lists (sweep.band and the scratch's bnext/bprev/bhead in internal.h): events
 * of later row bands wait unordered in their band's list until the sweep reaches it. */
static HOT_INLINE void band_unlink(sweep *w, int x)
{
    nspp_voronoi *vd = w->vd;
    const int pv = VOR_SCRATCH(vd)->u.s.bprev[x], nx = VOR_SCRATCH(vd)->u.s.bnext[x];
    if (pv >= 0)
        VOR_SCRATCH(vd)->u.s.bnext[pv] = (vidx)nx;
    else
        VOR_SCRATCH(vd)->u.s.bhead[ARC_WAITING - VOR_SCRATCH(vd)->u.s.arcs[x].heap] = (vidx)nx;
    if (nx >= 0)
        VOR_SCRATCH(vd)->u.s.bprev[nx] = (vidx)pv;
    VOR_SCRATCH(vd)->u.s.arcs[x].heap = NONE;
    w->n_waiting--;
}

/* Schedule arc x's event (it has none queued) of band b. */
static void event_add(sweep *w, int x, hkey key, int b)
{
    if (b <= w->band) {
        heap_add(w, x, key);
        return;
    }
    nspp_voronoi *vd = w->vd;
    const int h = VOR_SCRATCH(vd)->u.s.bhead[b];
    VOR_SCRATCH(vd)->u.s.akey[x] = key;
    VOR_SCRATCH(vd)->u.s.bprev[x] = NONE;
    VOR_SCRATCH(vd)->u.s.bnext[x] = (vidx)h;
    if (h >= 0)
        VOR_SCRATCH(vd)->u.s.bprev[h] = (vidx)x;
    VOR_SCRATCH(vd)->u.s.bhead[b] = (vidx)x;
    VOR_SCRATCH(vd)->u.s.arcs[x].heap = (vidx)(ARC_WAITING - b);
    w->n_waiting++;
}

/* Arc x's event, if any (pos: its arcs[].heap), is cancelled. */
static void event_cancel(sweep *w, int x, int pos)
{
    if (pos >= 0)
        event_remove(w, x);
    else if (pos <= ARC_WAITING)
        band_unlink(w, x);
}

/* Arc x's new key, or its event cancelled (0) when it has none; *pos: where its event
 * is. Inlining the hot helpers, the cancellation stays out of line (event_update is
 * smaller); otherwise the position is read once for both. */
#if NSPP_VORONOI_INLINE_HOT
static OUT_OF_LINE void event_cancel_call(sweep *w, int x)
{
    event_cancel(w, x, VOR_SCRATCH(w->vd)->u.s.arcs[x].heap);
}
static ALWAYS_INLINE int event_rekey(sweep *w, int x, hkey *key, int *pos)
{
    const vor_arc *A = VOR_SCRATCH(w->vd)->u.s.arcs;
    if (!event_key(w, x, key, 1)) {
        if (A[x].heap != NONE)
            event_cancel_call(w, x);
        return 0;
    }
    *pos = A[x].heap;
    return 1;
}
#else
static ALWAYS_INLINE int event_rekey(sweep *w, int x, hkey *key, int *pos)
{
    *pos = VOR_SCRATCH(w->vd)->u.s.arcs[x].heap;
    if (!event_key(w, x, key, 1)) {
        event_cancel(w, x, *pos);
        return 0;
    }
    return 1;
}
#endif

/* (Re)schedule the circle event where arc x (between its neighbours) vanishes, if
 * any: a heap entry is updated in place, a waiting one re-keyed in its band or moved,
 * or the event added or cancelled. */
static void event_update(sweep *w, int x)
{
    vor_arc *A = VOR_SCRATCH(w->vd)->u.s.arcs;
    hkey key;
    int pos;
    if (!event_rekey(w, x, &key, &pos))
        return;
    const int b = event_band(w, key);
    if (pos <= ARC_WAITING) {
        if (b == ARC_WAITING - pos) {
            VOR_SCRATCH(w->vd)->u.s.akey[x] = key; /* same band: the list has no order */
            return;
        }
        band_unlink(w, x);
    } else if (pos >= 0) {
        if (b <= w->band) {
            /* The order is exact (not only the key): try up, then down. */
            VOR_SCRATCH(w->vd)->u.s.hkey[pos] = key;
            heap_up(w, pos);
            if (A[x].heap == pos)
                heap_down(w, pos);
            return;
        }
        event_remove(w, x);
    }
    event_add(w, x, key, b);
}

/* Row bands for the event queue: a key's bits above band_kshift, so 2^(band_kshift -
 * KEY_BITS) rows each, as many as fit 2 n + 1 (the heads hold 2 NSPP_MAX_SITES + 2 with
 * the band after the last site): a few events per band. Sites denser than 2 a row
 * share a row's heap with many events (100 000 sites on 880 rows: about 100), so with
 * NSPP_VORONOI_ROW_PARTS a row is cut into 2^(KEY_BITS - band_kshift) parts, up to n / 2
 * bands and none narrower than BAND_MIN_KSHIFT (about 7 events each); whole rows serve a
 * firmware's few sites on up to 1 023 rows. */
static void queue_init(sweep *w, int n)
{
    const hkey key_rows = w->key_clamp; /* (ymax - ymin + 1) * KEY_ONE */
    const hkey cap = (hkey)(2 * (hkey)n + 1);
    int ks = KEY_BITS;
    while (((key_rows - 1) >> ks) + 1 > cap)
        ks++;
    while (ks > BAND_MIN_KSHIFT && !WHOLE_ROWS_ONLY && ((key_rows - 1) >> (ks - 1)) + 1 <= (hkey)n / 2u)
        ks--;
    w->band_kshift = ks;
    w->n_bands = (int)(((key_rows - 1) >> ks) + 1);
    band_set(w, 0);
    w->n_waiting = 0;
    vidx *bhead = VOR_SCRATCH(w->vd)->u.s.bhead;
    for (int k = 0; k <= w->n_bands; k++)
        bhead[k] = NONE;
}

/* ------------------------------------------------------------------ beach line (skip list) */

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

/* A new arc's site position (NSPP_VORONOI_ARC_POS). */
#if NSPP_VORONOI_ARC_POS
#define ARC_FRESH_PT , .pt = w->p[site]
#else
#define ARC_FRESH_PT
#endif

static ALWAYS_INLINE int arc_new(sweep *w, int site)
{
    if (w->n_arcs >= MAXA)
        return -1;
    const int x = w->n_arcs++;
    vor_arc *a = &VOR_SCRATCH(w->vd)->u.s.arcs[x];
    const vor_arc fresh = {.site = (vidx)site, .prev = NONE, .next = NONE, .prev2 = NONE,
                                     .next2 = SKIP_NOT_IN, .tower = NONE, .bp = NONE, .heap = NONE ARC_FRESH_PT};
    *a = fresh;
    return x;
}

/* Tower t's neighbours at level k >= 3. */
#define TPREV(vd, t, k) (VOR_SCRATCH(vd)->u.s.tprev[t][(k) - 3])
#define TNEXT(vd, t, k) (VOR_SCRATCH(vd)->u.s.tnext[t][(k) - 3])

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
static HOT_INLINE void arc_insert_after(sweep *w, int at, int x)
{
    nspp_voronoi *vd = w->vd;
    vor_arc *A = VOR_SCRATCH(vd)->u.s.arcs;
    if (at < 0) { /* the head: every level, all empty */
        A[x].next2 = NONE;
        A[x].tower = 0;
        VOR_SCRATCH(vd)->u.s.theight[0] = SKIP_LEVELS;
        /* NONE (its prev links are never read) */
        memset(VOR_SCRATCH(vd)->u.s.tnext[0], 0xff, sizeof VOR_SCRATCH(vd)->u.s.tnext[0]);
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
    VOR_SCRATCH(vd)->u.s.theight[t] = (vidx)h;
    for (int k = 3; k <= h; k++) {
        while (A[p].tower == NONE || VOR_SCRATCH(vd)->u.s.theight[A[p].tower] < k)
            p = k == 3 ? A[p].prev2 : TPREV(vd, A[p].tower, k - 1);
        /* DL_INSERT_AFTER with x's tower t at hand (LKNEXT would read it again). */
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
    vor_arc *A = VOR_SCRATCH(vd)->u.s.arcs;
    DL_UNLINK(L1NEXT, L1PREV, x);
    A[x].heap = ARC_DEAD; /* off the beach line: a stale hint (arc_find) */
    if (A[x].next2 == SKIP_NOT_IN)
        return;
    DL_UNLINK(L2NEXT, L2PREV, x);
    const int t = A[x].tower;
    if (t == NONE)
        return;
    for (int k = 3; k <= VOR_SCRATCH(vd)->u.s.theight[t]; k++)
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
    const vor_arc *A = VOR_SCRATCH(w->vd)->u.s.arcs;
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
    const vor_arc *A = VOR_SCRATCH(vd)->u.s.arcs;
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

COLD_CALL static nspp_status site_event(sweep *w, int s)
{
    vor_arc *A = VOR_SCRATCH(w->vd)->u.s.arcs;
    /* x - xmin < 2^21 and n_hints <= 512: the product fits int32 (no 64-bit division). */
    vidx *hint = &VOR_SCRATCH(w->vd)->u.s.hint[(w->p[s].x - w->xmin) * w->n_hints / w->x_cells];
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

COLD_CALL static nspp_status circle_event(sweep *w)
{
    const int x = VOR_SCRATCH(w->vd)->u.s.harc[0];
    nspp_voronoi *vd = w->vd;
    vor_arc *A = VOR_SCRATCH(vd)->u.s.arcs;
    const int la = A[x].prev, rc = A[x].next;
    const int a = A[la].site, b = A[x].site, c = A[rc].site;
    const unsigned h1 = (unsigned)A[x].bp, h2 = (unsigned)A[rc].bp; /* breakpoints: 2 edge + end */
    nspp_voronoi_edge *e1 = &vd->edges[h1 >> 1], *e2 = &vd->edges[h2 >> 1];
    const int o1 = e1->vertex[1 - (h1 & 1)], o2 = e2->vertex[1 - (h2 & 1)];
    int v = NONE;
    const hkey key = VOR_SCRATCH(vd)->u.s.hkey[0];
    VOR_CHECK(event_band(w, key) <= w->band); /* popped from a band the sweep has reached */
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
                VOR_SCRATCH(vd)->u.s.vparent[r2] = (vidx)v;
                vertex_mark_merged(vd, r2);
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
        VOR_SCRATCH(vd)->u.s.vparent[v] = (vidx)v;
        vt_set(w, v, a, b, c, tag);
        vertex_at_event(w, v, x, ARC_PT(w, A, la));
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

/* About sqrt(n / 2) hint buckets for n sites (uniform sites keep about sqrt(n) arcs on
 * the beach line): fewer than sqrt(n) buckets go stale less often, and a hint then finds
 * almost every site's arc within a step or two. */
static void hints_init(sweep *w, int n, int32_t xmin, int32_t xmax)
{
    w->xmin = xmin;
    w->x_cells = (int32_t)((int64_t)xmax - xmin + 1);
    w->n_hints = 1;
    while (w->n_hints < NSPP_VORONOI_HINTS && 2 * (w->n_hints + 1) * (w->n_hints + 1) <= n)
        w->n_hints++;
    for (int k = 0; k < w->n_hints; k++)
        VOR_SCRATCH(w->vd)->u.s.hint[k] = NONE;
}

static nspp_status nspp_vor_sweep(nspp_voronoi *vd, int m, int n, int32_t xmin, int32_t xmax, int32_t ymin,
                                  int32_t ymax, nspp_rect bounds, int *merged, int *small)
{
    /* A local: its fields are at fixed offsets from the frame (no register holds it). */
    sweep ws = {.vd = vd,
                .p = VOR_SCRATCH(vd)->sweep_xy,
                .ymin = ymin,
                .ymax = ymax,
                .key_clamp = (hkey)((uint64_t)((int64_t)ymax - ymin + 1) * KEY_ONE),
                .span_y = 2.0f * fl32((int64_t)ymax - ymin + 1),
                .small = (int64_t)xmax - xmin <= SMALL_SPAN && (int64_t)ymax - ymin <= SMALL_SPAN,
                .bx0 = bounds.x0,
                .by0 = bounds.y0};
    sweep *const w = &ws;
    queue_init(w, n);
    hints_init(w, n, xmin, xmax);
    const nspp_point *ps = w->p;
    nspp_status st = NSPP_OK;
    if (m > 0) {
        /* First row: arcs side by side, vertical edges from -infinity. */
        int i = 0, last = NONE;
        const int32_t y0 = ps[0].y;
        for (; i < m && ps[i].y == y0; i++) {
            const int x = arc_new(w, i);
            if (x < 0)
                return NSPP_ERR_CAPACITY;
            if (last >= 0) {
                const int e = edge_new(w, VOR_SCRATCH(vd)->u.s.arcs[last].site, i, NONE);
                if (e < 0)
                    return NSPP_ERR_CAPACITY;
                VOR_SCRATCH(vd)->u.s.arcs[x].bp = (vidx)(2 * e + 1);
            }
            arc_insert_after(w, last, x);
            last = x;
        }
        /* Key of the next site (a site at y goes before events with floor(y_e) >= y) and
         * its band; past the last site, above every key (key_clamp + 2^31 at most) and
         * every band. */
        hkey site_key;
        int site_band;
#define NEXT_SITE()                                                                            \
    (site_key = i < m ? (hkey)((hkey)(ps[i].y - ymin) * KEY_ONE) : (hkey)~(hkey)0,           \
     site_band = i < m ? (int)(site_key >> w->band_kshift) : INT_MAX)
        NEXT_SITE();
        /* The heap holds the events of the bands up to the sweep's: heap events before a
         * site of a later band come first; an empty heap lets the next band in. */
        while (st == NSPP_OK) {
            if (w->n_heap > 0 && site_key > VOR_SCRATCH(vd)->u.s.hkey[0]) {
                if (BAND_MIN_KSHIFT < KEY_BITS && VOR_SCRATCH(vd)->u.s.hkey[0] >= w->band_guard)
                    band_join(w); /* see band_set */
                else
                    st = circle_event(w);
            } else if (site_band <= w->band) {
                st = site_event(w, i++);
                NEXT_SITE();
            } else if (w->n_waiting > 0) {
                band_join(w);
            } else if (i < m) {
                band_set(w, site_band); /* no event waits before it */
            } else {
                break;
            }
        }
#undef NEXT_SITE
    }
    *merged = w->merged;
    *small = SWEEP_SMALL(w);
    return st;
}
