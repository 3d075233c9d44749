/* testbed --compile-map (testbed/compile_map.h, docs/scale.md#the-compiled-roadmap): the
 * blob it writes loads into the roadmap a planner builds for the same floor, byte for
 * byte the library's own blob; the C array form holds the same bytes; bad input exits 2
 * with nothing written. */
#include "check.h"
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <nspp/planner.h>
#include <nspp/roadmap.h>

#include "cli.h"
#include "scenario.h"
#include "tb_files.h"

const char *__lsan_default_suppressions(void);
const char *__lsan_default_suppressions(void) { return "leak:libOSMesa.so\nleak:libLLVM\nleak:libgallium\n"; }

static nspp_planner planner;
static tb_scenario sc;
static nspp_polygon polys[NSPP_MAX_OBSTACLES];

static int setup(void **state)
{
    (void)state;
    return tmpdir_make("cmap");
}

static int teardown(void **state)
{
    (void)state;
    return tmpdir_remove();
}

static int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* The roadmap this process builds for maps/NAME.json, as a blob in *out. */
static size_t library_blob(const char *file, uint8_t **out)
{
    char err[512];
    assert_int_equal(tb_scenario_load(file, &sc, err, sizeof err), 0);
    for (int k = 0; k < sc.n_obstacles; k++)
        polys[k] = (nspp_polygon){sc.obstacles[k].v, sc.obstacles[k].n};
    const nspp_map m = {{0, 0, sc.width_px, sc.height_px}, sc.circle ? NSPP_WORLD_CIRCLE : NSPP_WORLD_RECT, polys,
                        sc.n_obstacles};
    nspp_planner_def def = nspp_planner_def_default();
    def.radius_px = sc.robots[0].radius_px;
    def.window_px = 300.0f;
    assert_int_equal(nspp_planner_init(&planner, &def, &m), NSPP_OK);
    size_t len = 0;
    (void)nspp_roadmap_save(&planner.rm, NULL, 0, &len);
    *out = malloc(len);
    assert_int_equal(nspp_roadmap_save(&planner.rm, *out, len, &len), NSPP_OK);
    return len;
}

static void test_compile_map_blob_and_c_array(void **state)
{
    (void)state;
    static const char *const maps[] = {"maps/fig12a.json", "maps/fig12b.json", "maps/fig9.json"};
    for (int i = 0; i < 3; i++) {
        char bin[512], hdr[512];
        snprintf(bin, sizeof bin, "%s/map%d.bin", tmpdir, i);
        snprintf(hdr, sizeof hdr, "%s/map%d.h", tmpdir, i);
        assert_int_equal(run_cli("--compile-map", maps[i], "-o", bin, NULL, NULL), 0);
        assert_int_equal(run_cli("--compile-map", maps[i], "-o", hdr, "--c-array", "floor_roadmap"), 0);
        assert_false(exists(strcat(strcpy((char[600]){0}, bin), ".tmp")));
        size_t len = 0;
        uint8_t *b = slurp_bytes(bin, &len), *ref = NULL;
        assert_non_null(b);
        const size_t rlen = library_blob(maps[i], &ref);
        assert_int_equal(len, rlen);
        assert_memory_equal(b, ref, len);
        nspp_roadmap rm;
        assert_int_equal(nspp_roadmap_load(&rm, b, len), NSPP_OK);
        assert_int_equal(rm.n_nodes, planner.rm.n_nodes);
        assert_memory_equal(rm.pt, planner.rm.pt, sizeof rm.pt[0] * (size_t)rm.n_nodes);
        /* The header: its length macro and every byte of the array, in order. */
        size_t hlen = 0;
        uint8_t *h = slurp_bytes(hdr, &hlen);
        assert_non_null(h);
        char *text = calloc(hlen + 1, 1);
        memcpy(text, h, hlen);
        char want[96];
        snprintf(want, sizeof want, "#define floor_roadmap_LEN %zuu", len);
        assert_non_null(strstr(text, want));
        assert_non_null(strstr(text, "__attribute__((aligned(8)))"));
        const char *p = strchr(strstr(text, "= {"), '{') + 1;
        size_t k = 0;
        for (unsigned v; sscanf(p, " 0x%2x", &v) == 1; k++) {
            assert_true(k < len);
            assert_int_equal(v, b[k]);
            p = strstr(p, "0x") + 4;
            if (*p == ',')
                p++;
        }
        assert_int_equal(k, len);
        free(text);
        free(h);
        free(b);
        free(ref);
    }
}

#if NSPP_PLANNER_FLOOR
/* --floor: the compiled floor written beside the roadmap is byte for byte the library's
 * floor of the same planner (docs/scale.md#the-compiled-floor), and loads. */
static void test_compile_map_floor(void **state)
{
    (void)state;
    static const char *const maps[] = {"maps/fig12a.json", "maps/fig12c.json"};
    for (int i = 0; i < 2; i++) {
        char bin[512], fbin[512];
        snprintf(bin, sizeof bin, "%s/fl%d.bin", tmpdir, i);
        snprintf(fbin, sizeof fbin, "%s/fl%d.floor", tmpdir, i);
        assert_int_equal(run_cli("--compile-map", maps[i], "-o", bin, "--floor", fbin), 0);
        uint8_t *ref = NULL;
        (void)library_blob(maps[i], &ref);
        free(ref);
        size_t len = 0, want = 0;
        uint8_t *f = slurp_bytes(fbin, &len);
        assert_non_null(f);
        (void)nspp_planner_floor_save(&planner, NULL, 0, &want);
        uint8_t *lib = malloc(want);
        assert_int_equal(nspp_planner_floor_save(&planner, lib, want, &want), NSPP_OK);
        assert_int_equal(len, want);
        assert_memory_equal(f, lib, len);
        nspp_floor fl;
        assert_int_equal(nspp_floor_load(&fl, f, len), NSPP_OK);
        assert_int_equal(fl.n_sites, planner.n_static_sites);
        free(lib);
        free(f);
    }
    /* The same file for both: refused, nothing written. */
    char same[512];
    snprintf(same, sizeof same, "%s/same.bin", tmpdir);
    assert_int_equal(run_cli("--compile-map", "maps/fig12b.json", "-o", same, "--floor", same), 2);
    assert_false(exists(same));
}
#endif

/* Bad input: exit 2, one line, nothing written (no output, no temporary). */
static void test_compile_map_bad_input(void **state)
{
    (void)state;
    char out[512], tmp[600], bad[512];
    snprintf(out, sizeof out, "%s/bad.bin", tmpdir);
    snprintf(tmp, sizeof tmp, "%s.tmp", out);
    snprintf(bad, sizeof bad, "%s/bad.json", tmpdir);
    FILE *f = fopen(bad, "w");
    assert_non_null(f);
    fputs("{\"world\": {\"width\": 880, \"height\": 880}, \"robots\": [}\n", f);
    fclose(f);
    assert_int_equal(run_cli("--compile-map", "maps/nonexistent.json", "-o", out, NULL, NULL), 2);
    assert_int_equal(run_cli("--compile-map", bad, "-o", out, NULL, NULL), 2);
    assert_int_equal(run_cli("--compile-map", "maps/fig12b.json", NULL, NULL, NULL, NULL), 2);
    assert_int_equal(run_cli("--compile-map", NULL, NULL, NULL, NULL, NULL), 2);
    assert_int_equal(run_cli("--compile-map", "maps/fig12b.json", "-o", out, "--c-array", "9lives"), 2);
    assert_int_equal(run_cli("--compile-map", "maps/fig12b.json", "-o", out, "--radius", "0"), 2);
    assert_int_equal(run_cli("--compile-map", "maps/fig12b.json", "-o", out, "--bogus", NULL), 2);
    assert_int_equal(run_cli("--compile-map", "maps/fig12b.json", "-o", out, "--radius", NULL), 2);
    assert_false(exists(out));
    assert_false(exists(tmp));
#if NSPP_MAX_SITES < 1024
    /* A floor beyond the capacities: the limit named, nothing written. */
    assert_int_equal(run_cli("--compile-map", "maps/warehouse_4000_8.json", "-o", out, NULL, NULL), 2);
    assert_false(exists(out));
#endif
    /* An output directory that does not exist: a system error, nothing left behind. */
    char nodir[600];
    snprintf(nodir, sizeof nodir, "%s/no/such/dir.bin", tmpdir);
    assert_int_equal(run_cli("--compile-map", "maps/fig12b.json", "-o", nodir, NULL, NULL), 3);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_compile_map_blob_and_c_array),
        cmocka_unit_test(test_compile_map_bad_input),
#if NSPP_PLANNER_FLOOR
        cmocka_unit_test(test_compile_map_floor),
#endif
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
