/* The exact order of two circle events where their keys leave it open (see
 * sweep.c for the keys, internal.h and docs/voronoi-internals.md).
 *
 * An event is the point where an arc vanishes: the lowest point y_e = ay + (ny +
 * sqrt(nx^2 + ny^2)) / d of the circle through its site and its neighbours'. Keys
 * decide almost every comparison (different exact floors, a whole y_e against a fraction
 * in the same row, keys farther apart than KEY_TOL); the rest come here: the exact sign of A + sqrt(P1) - sqrt(P2), in 64-, 128- and 256-bit
 * arithmetic for spans up to SMALL_SPAN, in multiword integers beyond (degree 20). */
#include "internal.h"

/* ------------------------------------------------------------------ event order */

/* The circle of arc x's queued event relative to its left site a, as {nx, ny, d, ay}:
 * centre (nx, ny) / d, and a's row ay. Kept when the event was scheduled
 * (NSPP_VORONOI_TIE_CACHE: the same as from the arcs' current neighbours, since every
 * neighbour change reschedules; read in place, so the comparisons below stay plain
 * branches), or computed again from the arcs into buf. */
#if NSPP_VORONOI_TIE_CACHE
static inline const int64_t *event_terms(const sweep *w, int x, int64_t buf[4])
{
    (void)buf;
    return VOR_SCRATCH(w->vd)->u.s.eterm[x];
}
#else
static const int64_t *event_terms(const sweep *w, int x, int64_t buf[4])
{
    const vor_arc *A = VOR_SCRATCH(w->vd)->u.s.arcs;
    const nspp_point a = w->p[A[A[x].prev].site];
    int64_t t[3];
    circle_terms(a, w->p[A[x].site], w->p[A[A[x].next].site], t);
    buf[0] = t[0];
    buf[1] = t[1];
    buf[2] = t[2];
    buf[3] = a.y;
    return buf;
}
#endif

#if NSPP_VORONOI_INT128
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
#else
/* Unreachable: spans above SMALL_SPAN were rejected. */
static inline int event_cmp_big(int64_t nx1, int64_t ny1, int64_t d1, int64_t ay1, int64_t nx2, int64_t ny2,
                                int64_t d2, int64_t ay2)
{
    (void)nx1, (void)ny1, (void)d1, (void)ay1, (void)nx2, (void)ny2, (void)d2, (void)ay2;
    return 0;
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
static int nspp_vor_event_cmp_exact(const sweep *w, int x1, int x2)
{
    int64_t b1[4], b2[4];
    const int64_t *t1 = event_terms(w, x1, b1), *t2 = event_terms(w, x2, b2);
    const int64_t nx1 = t1[0], ny1 = t1[1], d1 = t1[2], ay1 = t1[3];
    const int64_t nx2 = t2[0], ny2 = t2[1], d2 = t2[2], ay2 = t2[3];
    /* Translates along x of one triple (a lattice, equally spaced corners): the same
     * circle offsets from the same row, so exactly the same y_e. */
    if (d1 == d2 && nx1 == nx2 && ny1 == ny2 && ay1 == ay2)
        return 0;
    if (SWEEP_SMALL(w)) {
        const int r = event_cmp_small(nx1, ny1, d1, ay1, nx2, ny2, d2, ay2);
        /* The small-span path against the multiword one. */
        VOR_CHECK(!NSPP_VORONOI_INT128 || r == event_cmp_big(nx1, ny1, d1, ay1, nx2, ny2, d2, ay2));
        return r;
    }
    return event_cmp_big(nx1, ny1, d1, ay1, nx2, ny2, d2, ay2);
}

