/* Voronoi benchmark: median build time, time per site and workspace bytes for
 * n = 100 ... 100 000 uniform integer sites in an 880 x 880 box and the same x1000.
 * Built with -DNSPP_MAX_SITES=131072 (see bench/voronoi.mk).
 *   bench_voronoi            the table
 *   bench_voronoi --once N S one build of N sites (scale S = 1 or 1000), for callgrind
 *   bench_voronoi --same-input  n = 1 000: one input built 64 times against 64 inputs
 *                               (best of 20 rounds each), what a repeated input is worth
 *   bench_voronoi --hash     a hash of the whole output of 6 000 diagrams (random,
 *                            lattices, collinear, duplicate, co-circular inputs): two builds
 *                            with the same hashes give the same output bit for bit */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <nspp/voronoi.h>

static nspp_voronoi vd;
static nspp_point pts[NSPP_MAX_SITES];

static uint64_t rng = 88172645463325252ull;
static uint32_t next_u32(void)
{
    rng ^= rng << 13;
    rng ^= rng >> 7;
    rng ^= rng << 17;
    return (uint32_t)(rng >> 16);
}

/* Input `seed` of n sites (seed 0: the one --once and callgrind build). */
static void make_sites(int n, int32_t scale, uint64_t seed)
{
    rng = 88172645463325252ull + (uint64_t)n + seed * 0x9E3779B97F4A7C15ull;
    if (rng == 0)
        rng = 1;
    for (int i = 0; i < n; i++)
        pts[i] = (nspp_point){(int32_t)(next_u32() % 881u) * scale, (int32_t)(next_u32() % 881u) * scale};
    /* Sub-pixel variety in the scaled box: any integer in [0, 880 * scale]. */
    if (scale > 1)
        for (int i = 0; i < n; i++)
            pts[i] = (nspp_point){(int32_t)(next_u32() % (uint32_t)(880 * scale + 1)),
                                  (int32_t)(next_u32() % (uint32_t)(880 * scale + 1))};
}

/* ------------------------------------------------------------------ output hash */

static uint64_t hash_state;
static void hash_u32(uint32_t v)
{
    for (int k = 0; k < 4; k++) { /* FNV-1a over the bytes, little-endian order */
        hash_state ^= (v >> (8 * k)) & 0xffu;
        hash_state *= 0x100000001b3ull;
    }
}
static void hash_float(float f)
{
    uint32_t b;
    memcpy(&b, &f, sizeof b);
    hash_u32(b);
}

/* The status and everything the public interface reads (values, not the index type's
 * bytes: builds with other capacities give the same hash). */
static void hash_build(const nspp_point *p, int n, nspp_rect b)
{
    const nspp_status st = nspp_voronoi_build(&vd, p, n, b);
    hash_u32((uint32_t)st);
    if (st != NSPP_OK)
        return;
    hash_u32((uint32_t)vd.n_sites);
    hash_u32((uint32_t)vd.n_duplicates);
    hash_u32((uint32_t)vd.n_vertices);
    hash_u32((uint32_t)vd.n_edges);
    hash_u32((uint32_t)vd.n_border_edges);
    for (int v = 0; v < vd.n_vertices; v++) {
        hash_float(vd.vertices[v].x);
        hash_float(vd.vertices[v].y);
        hash_u32(vd.vertex_flags[v]);
    }
    for (int e = 0; e < vd.n_edges + vd.n_border_edges; e++)
        for (int k = 0; k < 2; k++) {
            hash_u32((uint32_t)vd.edges[e].site[k]);
            hash_u32((uint32_t)vd.edges[e].vertex[k]);
        }
    for (int i = 0; i < n; i++)
        hash_u32((uint32_t)vd.site_rep[i]);
#if NSPP_VORONOI_CELLS
    for (int i = 0; i < n; i++) {
        const nspp_vor_index *ce;
        const int k = nspp_voronoi_cell(&vd, i, &ce);
        hash_u32((uint32_t)k);
        for (int j = 0; j < k; j++)
            hash_u32((uint32_t)ce[j]);
    }
#endif
}

/* Inputs of one family; `wide`: spans above 1023 px (NSPP_ERR_RANGE in narrow builds). */
static void hash_family(int family, int seed, int wide)
{
    rng = 0x9E3779B97F4A7C15ull * (uint64_t)(seed + 1) + (uint64_t)family;
    const int32_t S = wide ? 1000 : 1; /* scale */
    const int32_t box = wide ? 880000 : 880;
    nspp_rect b = {0, 0, box, box};
    int n = 0;
    switch (family) {
    case 0: { /* uniform, 3 ... 400 sites */
        n = 3 + (int)(next_u32() % 398u);
        for (int i = 0; i < n; i++)
            pts[i] = (nspp_point){(int32_t)(next_u32() % (uint32_t)(box + 1)), (int32_t)(next_u32() % (uint32_t)(box + 1))};
        break;
    }
    case 1: { /* small box, many ties: sites on a coarse grid with repeats */
        n = 3 + (int)(next_u32() % 200u);
        const uint32_t g = 2u + next_u32() % 12u;
        for (int i = 0; i < n; i++)
            pts[i] = (nspp_point){(int32_t)(next_u32() % g) * 40 * S, (int32_t)(next_u32() % g) * 40 * S};
        break;
    }
    case 2: { /* a lattice, square or skewed, offset */
        const int nx = 2 + (int)(next_u32() % 14u), ny = 1 + (int)(next_u32() % 14u);
        const int32_t dx = (int32_t)(8u + next_u32() % 50u) * S, dy = (int32_t)(8u + next_u32() % 50u) * S;
        const int32_t sk = (int32_t)(next_u32() % 3u) * dx / 2, ox = (int32_t)(next_u32() % 20u) * S;
        for (int j = 0; j < ny; j++)
            for (int i = 0; i < nx; i++) {
                const int32_t x = ox + i * dx + (j & 1) * sk, y = ox + j * dy;
                if (x <= box && y <= box)
                    pts[n++] = (nspp_point){x, y};
            }
        break;
    }
    case 3: { /* collinear: one row, one column or one diagonal */
        n = 2 + (int)(next_u32() % 60u);
        const int dir = (int)(next_u32() % 3u);
        const int32_t step = (int32_t)(1u + next_u32() % 13u) * S, c = (int32_t)(next_u32() % 400u) * S;
        for (int i = 0; i < n; i++) {
            const int32_t t = i * step;
            pts[i] = dir == 0 ? (nspp_point){t, c} : dir == 1 ? (nspp_point){c, t} : (nspp_point){t, t};
        }
        break;
    }
    case 4: { /* duplicates: a few positions repeated in shuffled order */
        const int k = 1 + (int)(next_u32() % 30u);
        n = k + (int)(next_u32() % 100u);
        for (int i = 0; i < k; i++)
            pts[i] = (nspp_point){(int32_t)(next_u32() % (uint32_t)(box + 1)), (int32_t)(next_u32() % (uint32_t)(box + 1))};
        for (int i = k; i < n; i++)
            pts[i] = pts[next_u32() % (uint32_t)k];
        break;
    }
    case 5: { /* co-circular: the lattice points of a circle of radius 65 or 325 (x S), a
               * centre site maybe, and square corners */
        const int32_t r = (next_u32() & 1u) ? 65 : 325, cx = 440 * S, cy = 440 * S;
        const int64_t r2 = (int64_t)r * r;
        for (int32_t x = -r; x <= r; x++) {
            int32_t y = (int32_t)sqrt((double)(r2 - (int64_t)x * x));
            while ((int64_t)y * y > r2 - (int64_t)x * x)
                y--;
            while ((int64_t)(y + 1) * (y + 1) <= r2 - (int64_t)x * x)
                y++;
            if ((int64_t)y * y == r2 - (int64_t)x * x) {
                pts[n++] = (nspp_point){cx + x * S, cy + y * S};
                if (y != 0)
                    pts[n++] = (nspp_point){cx + x * S, cy - y * S};
            }
        }
        if (next_u32() & 1u)
            pts[n++] = (nspp_point){cx, cy};
        for (int q = 0; q < 4; q++) { /* small squares: degree-4 vertices */
            const int32_t qx = (int32_t)(next_u32() % 800u) * S, qy = (int32_t)(next_u32() % 800u) * S;
            const int32_t a = (int32_t)(1u + next_u32() % 60u) * S;
            pts[n++] = (nspp_point){qx, qy};
            pts[n++] = (nspp_point){qx + a, qy};
            pts[n++] = (nspp_point){qx, qy + a};
            pts[n++] = (nspp_point){qx + a, qy + a};
        }
        break;
    }
    default: { /* sites on the bounds and vertices near them: a box barely larger */
        n = 3 + (int)(next_u32() % 40u);
        const int32_t w = (int32_t)(20u + next_u32() % 200u) * S;
        for (int i = 0; i < n; i++)
            pts[i] = (nspp_point){(int32_t)(next_u32() % 5u) * w / 4, (int32_t)(next_u32() % 5u) * w / 4};
        b = (nspp_rect){0, 0, w, w};
        break;
    }
    }
    hash_build(pts, n, b);
}

/* Narrow builds reject the wide spans (their statuses are in the second hash). */
static int hash_all(void)
{
    enum { FAMILIES = 7, PER_FAMILY = 500 };
    for (int wide = 0; wide < 2; wide++) {
        hash_state = 0xcbf29ce484222325ull;
        int count = 0;
        for (int f = 0; f < FAMILIES; f++)
            for (int s = 0; s < PER_FAMILY; s++, count++)
                hash_family(f, s, wide);
        printf("%s: %d diagrams, hash %016llx\n", wide ? "spans up to 880 000 px" : "spans up to 880 px", count,
               (unsigned long long)hash_state);
    }
    return 0;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static int cmp_d(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int main(int argc, char **argv)
{
    if (argc == 2 && strcmp(argv[1], "--hash") == 0)
        return hash_all();
    if (argc == 4 && strcmp(argv[1], "--once") == 0) {
        const int n = atoi(argv[2]);
        const int32_t scale = atoi(argv[3]);
        make_sites(n, scale, 0);
        const nspp_rect b = {0, 0, 880 * scale, 880 * scale};
        const nspp_status st = nspp_voronoi_build(&vd, pts, n, b);
        printf("n=%d scale=%d: %s, %d vertices, %d edges\n", n, (int)scale, nspp_status_str(st), vd.n_vertices,
               vd.n_edges);
        return st == NSPP_OK ? 0 : 1;
    }
    if (argc == 2 && strcmp(argv[1], "--same-input") == 0) {
        enum { K = 64, N = 1000 };
        static nspp_point in[K][N];
        for (int k = 0; k < K; k++) {
            make_sites(N, 1, (uint64_t)k);
            memcpy(in[k], pts, sizeof in[k]);
        }
        const nspp_rect b = {0, 0, 880, 880};
        double same = 1e9, own = 1e9;
        for (int r = 0; r < 20; r++) {
            double t0 = now_s();
            for (int k = 0; k < K; k++)
                (void)nspp_voronoi_build(&vd, in[0], N, b);
            const double t1 = now_s();
            for (int k = 0; k < K; k++)
                (void)nspp_voronoi_build(&vd, in[k], N, b);
            const double t2 = now_s();
            same = t1 - t0 < same ? t1 - t0 : same;
            own = t2 - t1 < own ? t2 - t1 : own;
        }
        printf("n=1000, best of 20 rounds of 64 builds: one input %.1f ns per site, 64 inputs %.1f ns per site\n",
               same / K / N * 1e9, own / K / N * 1e9);
        return 0;
    }
    /* The 30 x 30 lattice (900 sites, above the default NSPP_MAX_SITES of the unit
     * tests): one degree-4 vertex per lattice square, 2 * 30 * 29 edges. */
    {
        int n = 0;
        for (int i = 0; i < 30; i++)
            for (int j = 0; j < 30; j++)
                pts[n++] = (nspp_point){20 + 20 * i, 20 + 20 * j};
        const nspp_status st = nspp_voronoi_build(&vd, pts, n, (nspp_rect){0, 0, 620, 620});
        int inner = 0;
        for (int v = 0; v < vd.n_vertices; v++)
            inner += !(vd.vertex_flags[v] & NSPP_VORONOI_VERTEX_BORDER);
        printf("lattice 30x30: %s, %d interior vertices (expect 841), %d edges (expect 1740): %s\n",
               nspp_status_str(st), inner, vd.n_edges, st == NSPP_OK && inner == 841 && vd.n_edges == 1740 ? "ok" : "FAIL");
    }
    static const int sizes[] = {100, 1000, 10000, 100000};
    static const int32_t scales[] = {1, 1000};
    /* Rounds interleave the sizes, so a slow spell of the machine hits every size of a
     * round alike: each round takes the median over reps[k] builds of each size, the
     * table shows the median over rounds, and "vs n=1000" is the median over rounds of
     * that round's time per site against the same round's n = 1000 figure. Every build
     * has inputs of its own (made before its clock starts): the same input built again
     * and again trains the branch predictor on it (n = 1 000: about 216 against 348 ns per
     * site, --same-input), which no real build gets and the one build of 100 000 sites
     * cannot. */
    static const int reps[] = {101, 51, 9, 1};
    enum { ROUNDS = 15 };
    printf("nspp_voronoi_build, uniform integer sites (NSPP_MAX_SITES=%d, sizeof(nspp_voronoi)=%zu bytes = %.1f per site)\n",
           NSPP_MAX_SITES, sizeof(nspp_voronoi), (double)sizeof(nspp_voronoi) / NSPP_MAX_SITES);
    printf("%d rounds; a round times every size (median of 101, 51, 9 and 1 builds, each of its own input); median over "
           "rounds\n",
           ROUNDS);
    printf("%-10s %8s %12s %12s %12s %12s\n", "box", "n", "median ms", "ns/site", "vs n=1000", "vertices");
    for (int sc = 0; sc < 2; sc++) {
        static double per[4][ROUNDS], ratio[4][ROUNDS];
        int nv[4] = {0};
        for (int r = 0; r < ROUNDS; r++) {
            for (int k = 0; k < 4; k++) {
                const int n = sizes[k];
                const nspp_rect b = {0, 0, 880 * scales[sc], 880 * scales[sc]};
                double t[101];
                for (int i = 0; i < reps[k]; i++) {
                    make_sites(n, scales[sc], (uint64_t)(r * reps[k] + i));
                    const double t0 = now_s();
                    const nspp_status st = nspp_voronoi_build(&vd, pts, n, b);
                    t[i] = now_s() - t0;
                    if (st != NSPP_OK) {
                        printf("build failed: %s\n", nspp_status_str(st));
                        return 1;
                    }
                    if (r == 0 && i == 0)
                        nv[k] = vd.n_vertices; /* input 0, as --once */
                }
                qsort(t, (size_t)reps[k], sizeof t[0], cmp_d);
                per[k][r] = t[reps[k] / 2] / n * 1e9;
            }
            for (int k = 0; k < 4; k++)
                ratio[k][r] = per[k][r] / per[1][r];
        }
        for (int k = 0; k < 4; k++) {
            qsort(per[k], ROUNDS, sizeof per[k][0], cmp_d);
            qsort(ratio[k], ROUNDS, sizeof ratio[k][0], cmp_d);
            const double p = per[k][ROUNDS / 2];
            char rs[16] = "-";
            if (k > 1)
                snprintf(rs, sizeof rs, "%.2fx", ratio[k][ROUNDS / 2]);
            printf("%-10s %8d %12.4f %12.1f %12s %12d\n", sc ? "880000^2" : "880^2", sizes[k], p * sizes[k] * 1e-6, p, rs,
                   nv[k]);
            if (k == 1)
                printf("%-10s %8s  vs references at n=1000: jc_voronoi 0.85 ms -> %.2fx, Boost.Polygon 1.05 ms -> %.2fx\n",
                       "", "", p * 1e-3 / 0.85, p * 1e-3 / 1.05);
        }
        printf("%-10s time per site 1 000 -> 100 000: %.2fx (rounds: min %.2fx, max %.2fx; target <= 1.5x)\n",
               sc ? "880000^2" : "880^2", ratio[3][ROUNDS / 2], ratio[3][0], ratio[3][ROUNDS - 1]);
    }
    return 0;
}
