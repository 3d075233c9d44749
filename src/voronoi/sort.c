/* Voronoi sites in sweep order (see internal.h). */
#include "internal.h"

/* Sites by (y, x, index): stable LSD radix sort, 8-bit digits, on the key
 * (y - ymin) 2^b + (x - xmin), 2^b > xmax - xmin (both below 2^20, checked by the
 * caller; skey is 40 or 20 bits, see KEY_BITS; the fewer bits, the fewer passes: 3 for
 * an 880 px map instead of 4). Out of line on the firmware (COLD_CALL): inlined into the
 * build it costs the sweep loop registers (docs/voronoi-internals.md). */
COLD_CALL static void nspp_vor_sort_sites(nspp_voronoi *vd, int n, const nspp_point *p, int32_t xmin,
                                          int32_t xmax, int32_t ymin, int32_t ymax)
{
    int b = 0, by = 0;
    while (b < 20 && ((int64_t)xmax - xmin) >> b != 0)
        b++;
    while (by < 20 && ((int64_t)ymax - ymin) >> by != 0)
        by++;
    const int passes = (b + by + 7) / 8; /* the digits of the largest key */
    /* The last pass reads key2 and writes the sweep's order array, which overlays key. */
    vor_phases *u = &VOR_SCRATCH(vd)->u;
    skey *key = passes & 1 ? u->r.key2 : u->r.key, *key2 = passes & 1 ? u->r.key : u->r.key2;
    vidx *o = u->r.idx, *o2 = u->r.idx2;
    vidx *const order = u->s.order;
    vidx *const count = u->r.count; /* counts <= n <= NSPP_MAX_SITES fit the index type */
    memset(count, 0, sizeof u->r.count);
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
            memset(count, 0, sizeof u->r.count);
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
