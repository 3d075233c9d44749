#include <math.h>

#include <nspp/shortcut.h>

#include "nspp_math.h"

static nspp_point route_point(const nspp_point *pts, const nspp_graph_index *idx, int k)
{
    return idx != NULL ? pts[idx[k]] : pts[k];
}

nspp_status nspp_shortcut_path(const nspp_point *pts, const nspp_graph_index *idx, int n, nspp_shortcut_free_fn seg_free,
                               void *ctx, nspp_point *out, int max_out, int *n_out)
{
    NSPP_ASSERT(pts != NULL && seg_free != NULL && out != NULL && n_out != NULL);
    *n_out = 0;
    if (n < 1)
        return NSPP_ERR_INVALID;
    if (max_out < 1)
        return NSPP_ERR_CAPACITY;
    /* Algorithm 1, line 2: the first kept point is the route's first point. */
    out[0] = route_point(pts, idx, 0);
    int r = 1;
    int scan = 0;
    while (scan < n - 1) {
        const nspp_point a = route_point(pts, idx, scan);
        int next = scan + 1; /* kept when nothing is visible (see header) */
        /* Lines 4-8: "check" from the target back to scan + 1; the first free one wins.
         * scan + 1 itself is the answer whether its segment is free or not: not tested. */
        for (int check = n - 1; check > scan + 1; check--) {
            if (seg_free(ctx, a, route_point(pts, idx, check))) {
                next = check;
                break;
            }
        }
        if (r >= max_out)
            return NSPP_ERR_CAPACITY;
        out[r++] = route_point(pts, idx, next);
        scan = next;
    }
    *n_out = r;
    return NSPP_OK;
}

static float seg_len(nspp_point a, nspp_point b)
{
    const float dx = (float)(b.x - a.x), dy = (float)(b.y - a.y);
    return sqrtf(dx * dx + dy * dy);
}

static nspp_point lerp_point(nspp_point p, float tx, float ty, float f)
{
    const nspp_point q = {nspp_roundi((float)p.x + f * (tx - (float)p.x)),
                          nspp_roundi((float)p.y + f * (ty - (float)p.y))};
    return q;
}

static bool same(nspp_point a, nspp_point b)
{
    return a.x == b.x && a.y == b.y;
}

/* Pull pts[i] towards its projection on the neighbours' segment. */
static bool pull(nspp_point *pts, int i, nspp_shortcut_free_fn seg_free, void *ctx, int steps)
{
    const nspp_point a = pts[i - 1], p = pts[i], b = pts[i + 1];
    const float abx = (float)(b.x - a.x), aby = (float)(b.y - a.y);
    const float ab2 = abx * abx + aby * aby;
    float u = ab2 > 0.0f ? ((float)(p.x - a.x) * abx + (float)(p.y - a.y) * aby) / ab2 : 0.0f;
    u = u < 0.0f ? 0.0f : u > 1.0f ? 1.0f : u;
    /* |a q| + |q b| is convex and minimal at the projection t: it shrinks on p -> t. */
    const float tx = (float)a.x + u * abx, ty = (float)a.y + u * aby;
    float lo = 0.0f, hi = 1.0f;
    nspp_point best = p;
    float best_len = seg_len(a, p) + seg_len(p, b);
    for (int s = 0; s < steps; s++) {
        const float mid = 0.5f * (lo + hi);
        const nspp_point q = lerp_point(p, tx, ty, mid);
        if (!same(q, best) && seg_free(ctx, a, q) && seg_free(ctx, q, b)) {
            lo = mid;
            const float l = seg_len(a, q) + seg_len(q, b);
            if (l < best_len) {
                best = q;
                best_len = l;
            }
        } else {
            hi = mid;
        }
    }
    if (same(best, p))
        return false;
    pts[i] = best;
    return true;
}

/* Replace pts[i] by two points on its segments when the cut between them is free. */
static bool cut(nspp_point *pts, int *n, int i, nspp_shortcut_free_fn seg_free, void *ctx, int steps)
{
    const nspp_point a = pts[i - 1], p = pts[i], b = pts[i + 1];
    float lo = 0.0f, hi = 1.0f;
    bool found = false;
    nspp_point q1 = p, q2 = p;
    const float old_len = seg_len(a, p) + seg_len(p, b);
    /* The cut at depth f (c1, c2 at fraction f towards a, b) saves f * (old_len - |a b|)
     * before rounding: once even the cut at hi would save under 0.5 px, no cut below it is
     * accepted and the halvings are skipped (hi = 1 cuts to a-b). */
    const float full_gain = old_len - seg_len(a, b);
    for (int s = 0; s < steps; s++) {
        if (!found && hi * full_gain < 0.5f)
            return false;
        const float mid = 0.5f * (lo + hi);
        const nspp_point c1 = lerp_point(p, (float)a.x, (float)a.y, mid);
        const nspp_point c2 = lerp_point(p, (float)b.x, (float)b.y, mid);
        if (!same(c1, c2) && seg_free(ctx, c1, c2)) {
            lo = mid;
            q1 = c1;
            q2 = c2;
            found = true;
        } else {
            hi = mid;
        }
    }
    if (!found || same(q1, p) || same(q2, p))
        return false;
    /* Worth a point only if it saves half a pixel; rounding moved q1, q2 off the old
     * segments, so re-check those pieces. */
    const float new_len = seg_len(a, q1) + seg_len(q1, q2) + seg_len(q2, b);
    if (!(new_len < old_len - 0.5f) || !seg_free(ctx, a, q1) || !seg_free(ctx, q2, b))
        return false;
    for (int k = *n; k > i + 1; k--)
        pts[k] = pts[k - 1];
    pts[i] = q1;
    pts[i + 1] = q2;
    (*n)++;
    return true;
}

/* Bit masks over path indices (bit i: pts[i]), as wide as a path of NSPP_MAX_PATH needs;
 * points past the last bit are always revisited. */
#if NSPP_MAX_PATH <= 32
typedef uint32_t path_bits;
#else
typedef uint64_t path_bits;
#endif
#define PATH_BITS ((int)(8 * sizeof(path_bits)))
/* 0: revisit idle points too (the reference the tests compare with). */
#ifndef NSPP_TIGHTEN_SKIP_IDLE
#define NSPP_TIGHTEN_SKIP_IDLE 1
#endif
#define ALL_BITS (~(path_bits)0)

/* The mask after the path lost (grew) a point at i: the bits above move down (up); a bit
 * coming in from past the tracked ones, or for the new point, comes in set. */
static path_bits bits_removed(path_bits m, int i)
{
    const path_bits low = i < PATH_BITS ? ((path_bits)1 << i) - 1u : ALL_BITS;
    return (m & low) | ((m >> 1) & ~low) | ((path_bits)1 << (PATH_BITS - 1));
}

static path_bits bits_inserted(path_bits m, int i)
{
    const path_bits keep = i < PATH_BITS - 1 ? ((path_bits)2 << i) - 1u : ALL_BITS;
    return (m & keep) | ((m << 1) & ~keep) | (i < PATH_BITS - 1 ? (path_bits)1 << (i + 1) : 0u);
}

/* Bits i - 1 ... i + k - 2 (k of them, i >= 1), all when that reaches past the last. */
static path_bits run_at(int i, int k)
{
    return i + k - 2 < PATH_BITS ? (((path_bits)1 << k) - 1u) << (i - 1) : ALL_BITS;
}

void nspp_shortcut_tighten(nspp_point *pts, int *n, int max, nspp_shortcut_free_fn seg_free, void *ctx, int passes,
                       int steps)
{
    NSPP_ASSERT(pts != NULL && n != NULL && seg_free != NULL);
    /* Points to revisit: a point whose neighbours did not move in the last sweep would
     * give the same answers, so it waits for one that did. */
    path_bits dirty = ALL_BITS;
    /* Points whose three (neighbours and itself) changed since a visit that did nothing:
     * a visit depends on those three alone (and on room to grow), so one that did nothing
     * would do nothing again and is skipped. Saves tests, never changes a result. */
    path_bits stale = ALL_BITS;
    const path_bits keep_idle = NSPP_TIGHTEN_SKIP_IDLE ? 0u : ALL_BITS;
    for (int pass = 0; pass < passes && dirty != 0; pass++) {
        path_bits next = 0;
        for (int i = 1; i + 1 < *n; i++) {
            if (i < PATH_BITS && (((dirty & (stale | keep_idle)) >> i) & 1u) == 0)
                continue;
            /* The neighbours see each other: the point is not needed. */
            if (seg_free(ctx, pts[i - 1], pts[i + 1])) {
                for (int k = i; k + 1 < *n; k++)
                    pts[k] = pts[k + 1];
                (*n)--;
                stale = bits_removed(stale, i) | run_at(i, 2); /* i - 1 and i */
                i--;
                next = dirty = ALL_BITS; /* indices shifted: revisit all */
                continue;
            }
            const bool moved = pull(pts, i, seg_free, ctx, steps);
            const bool room = *n < max;
            if (room && cut(pts, n, i, seg_free, ctx, steps)) {
                stale = bits_inserted(stale, i) | run_at(i, 4); /* i - 1 ... i + 2 */
                /* q2 is next; its turn comes in the next sweep. */
                next = dirty = ALL_BITS;
                i++;
                continue;
            }
            if (moved) {
                stale |= run_at(i, 3);
                next |= run_at(i, 3);
            } else if (room && i < PATH_BITS) {
                stale &= ~((path_bits)1 << i); /* did nothing: would do nothing again */
            }
        }
        dirty = next;
    }
}
