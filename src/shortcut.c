#include <nspp/shortcut.h>

static nspp_point route_point(const nspp_point *pts, const uint16_t *idx, int k)
{
    return idx != NULL ? pts[idx[k]] : pts[k];
}

nspp_status nspp_path_shortcut(const nspp_point *pts, const uint16_t *idx, int n, nspp_segment_free_fn seg_free,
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
        /* Lines 4-8: "check" from the target back to scan + 1; the first free one wins. */
        for (int check = n - 1; check > scan; check--) {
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
