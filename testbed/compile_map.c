/* testbed --compile-map (compile_map.h, docs/scale.md#the-compiled-roadmap). */
#include "compile_map.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <nspp/planner.h>
#include <nspp/roadmap.h>

#include "scenario.h"

static int usage_error(const char *what)
{
    fprintf(stderr, "testbed: --compile-map: %s (usage: testbed --compile-map scenario.json -o map.bin "
                    "[--c-array NAME] [--radius PX] [--floor FILE])\n", what);
    return 2;
}

static int c_identifier(const char *s)
{
    if (!s[0] || !(isalpha((unsigned char)s[0]) || s[0] == '_') || strlen(s) > 63)
        return 0;
    for (const char *c = s; *c; c++)
        if (!(isalnum((unsigned char)*c) || *c == '_'))
            return 0;
    return 1;
}

/* The blob as a C header: a 4-byte aligned const array (nspp_roadmap_load needs the
 * alignment) and its length. */
static int write_c_array(FILE *fp, const char *name, const char *src, const uint8_t *b, size_t len)
{
    int bad = fprintf(fp,
                      "/* The static roadmap of %s, compiled by testbed --compile-map (docs/scale.md#the-compiled-roadmap).\n"
                      " * nspp_roadmap_load(&rm, %s, %s_LEN) reads it in place. Generated: do not edit. */\n"
                      "#include <stddef.h>\n#include <stdint.h>\n\n#define %s_LEN %zuu\n"
                      "static const uint8_t %s[%s_LEN] __attribute__((aligned(8))) = {",
                      src, name, name, name, len, name, name) < 0;
    for (size_t k = 0; k < len && !bad; k++)
        bad = fprintf(fp, "%s0x%02x%s", k % 16 == 0 ? "\n    " : "", b[k], k + 1 < len ? "," : "") < 0;
    return bad || fprintf(fp, "\n};\n") < 0;
}

/* The compiled floor as a C header (docs/scale.md#the-compiled-floor): the blob as
 * NAME_floor, and the map and the robots' legs it was compiled from, so a firmware image
 * needs nothing else from the scenario. */
static int write_c_floor(FILE *fp, const char *name, const char *src, const uint8_t *b, size_t len,
                         const tb_scenario *sc)
{
    int bad = fprintf(fp,
                      "/* The compiled floor of %s, compiled by testbed --compile-map --floor\n"
                      " * (docs/scale.md#the-compiled-floor): nspp_floor_load(&f, %s_floor, %s_floor_LEN) reads\n"
                      " * it in place; %s_map is the map it was compiled for, %s_start / %s_goal the\n"
                      " * scenario's robots' legs. Generated: do not edit. */\n"
                      "#include <stddef.h>\n#include <stdint.h>\n#include <nspp/map.h>\n\n#define %s_floor_LEN %zuu\n"
                      "static const uint8_t %s_floor[%s_floor_LEN] __attribute__((aligned(8))) = {",
                      src, name, name, name, name, name, name, len, name, name) < 0;
    for (size_t k = 0; k < len && !bad; k++)
        bad = fprintf(fp, "%s0x%02x%s", k % 16 == 0 ? "\n    " : "", b[k], k + 1 < len ? "," : "") < 0;
    bad = bad || fprintf(fp, "\n};\n\nstatic const nspp_point %s_vertices[] = {", name) < 0;
    int nv = 0;
    for (int i = 0; i < sc->n_obstacles && !bad; i++)
        for (int k = 0; k < sc->obstacles[i].n && !bad; k++, nv++)
            bad = fprintf(fp, "%s{%d, %d},", nv % 8 == 0 ? "\n    " : "", (int)sc->obstacles[i].v[k].x,
                          (int)sc->obstacles[i].v[k].y) < 0;
    if (nv == 0)
        bad = bad || fprintf(fp, "{0, 0}") < 0;
    bad = bad || fprintf(fp, "\n};\nstatic const nspp_polygon %s_obstacles[] = {", name) < 0;
    nv = 0;
    for (int i = 0; i < sc->n_obstacles && !bad; i++) {
        bad = fprintf(fp, "%s{%s_vertices + %d, %d},", i % 4 == 0 ? "\n    " : "", name, nv, sc->obstacles[i].n) < 0;
        nv += sc->obstacles[i].n;
    }
    if (sc->n_obstacles == 0)
        bad = bad || fprintf(fp, "{NULL, 0}") < 0;
    bad = bad || fprintf(fp,
                         "\n};\nstatic const nspp_map %s_map = {{0, 0, %d, %d}, %s, %s_obstacles, %d};\n"
                         "#define %s_ROBOTS %d\nstatic const nspp_point %s_start[] = {",
                         name, (int)sc->width_px, (int)sc->height_px, sc->circle ? "NSPP_WORLD_CIRCLE" : "NSPP_WORLD_RECT",
                         name, sc->n_obstacles, name, sc->n_robots, name) < 0;
    for (int k = 0; k < sc->n_robots && !bad; k++)
        bad = fprintf(fp, "{%ld, %ld},", lroundf(sc->robots[k].start.x), lroundf(sc->robots[k].start.y)) < 0;
    bad = bad || fprintf(fp, "};\nstatic const nspp_point %s_goal[] = {", name) < 0;
    for (int k = 0; k < sc->n_robots && !bad; k++)
        bad = fprintf(fp, "{%ld, %ld},", lroundf(sc->robots[k].goal.x), lroundf(sc->robots[k].goal.y)) < 0;
    return bad || fprintf(fp, "};\n") < 0;
}

/* Write `len` bytes (or their C form) to path through path.tmp; 0 on success. */
static int write_out(const char *path, const uint8_t *b, size_t len, int (*c_form)(FILE *, const char *, const char *,
                     const uint8_t *, size_t, const tb_scenario *), const char *name, const char *src, const tb_scenario *sc)
{
    char tmp[1000];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    FILE *fp = fopen(tmp, "wb");
    int bad = !fp;
    if (!bad)
        bad = c_form ? c_form(fp, name, src, b, len, sc) : fwrite(b, 1, len, fp) != len;
    if (fp && fclose(fp))
        bad = 1;
    if (bad || rename(tmp, path)) {
        fprintf(stderr, "testbed: %s: cannot write: %s\n", path, strerror(errno));
        remove(tmp);
        return 1;
    }
    return 0;
}

int tb_compile_map_main(int argc, char **argv)
{
    const char *in = NULL, *out = NULL, *array = NULL, *floor_out = NULL;
    float radius = 0.0f;
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i], *arg = i + 1 < argc ? argv[i + 1] : NULL;
        if (!strcmp(a, "--compile-map") || !strcmp(a, "-o") || !strcmp(a, "--c-array") || !strcmp(a, "--radius") ||
            !strcmp(a, "--floor")) {
            if (!arg) {
                fprintf(stderr, "testbed: %s: needs an argument\n", a);
                return 2;
            }
            i++;
            if (!strcmp(a, "--compile-map")) {
                if (in)
                    return usage_error("one scenario file");
                in = arg;
            } else if (!strcmp(a, "-o")) {
                out = arg;
            } else if (!strcmp(a, "--floor")) {
                floor_out = arg;
            } else if (!strcmp(a, "--c-array")) {
                if (!c_identifier(arg)) {
                    fprintf(stderr, "testbed: --c-array: a C identifier (letters, digits, '_', not starting with a "
                                    "digit, at most 63), got \"%s\"\n", arg);
                    return 2;
                }
                array = arg;
            } else {
                char *end;
                errno = 0;
                const double v = strtod(arg, &end);
                if (errno || *end || !(v >= 1.0 && v <= 1000.0)) {
                    fprintf(stderr, "testbed: --radius: a robot radius in px, 1 ... 1000, got \"%s\"\n", arg);
                    return 2;
                }
                radius = (float)v;
            }
        } else {
            fprintf(stderr, "testbed: --compile-map: unexpected argument \"%s\"\n", a);
            return 2;
        }
    }
    if (!in)
        return usage_error("a scenario file is needed");
    if (!out)
        return usage_error("-o FILE is needed");
    if (strlen(out) > 900 || (floor_out && strlen(floor_out) > 900))
        return usage_error("the output path is longer than 900 characters");
    if (floor_out && !strcmp(floor_out, out))
        return usage_error("--floor FILE and -o FILE must differ");
    static tb_scenario sc;
    char err[512];
    if (tb_scenario_load(in, &sc, err, sizeof err)) {
        fprintf(stderr, "%s\n", err);
        return 2;
    }
    if (radius == 0.0f) { /* the robots' radius: one roadmap per radius */
        for (int k = 0; k < sc.n_robots; k++) {
            if (radius != 0.0f && sc.robots[k].radius_px != radius) {
                fprintf(stderr, "%s: robots: radii %g and %g px: a roadmap is built for one radius, give --radius PX\n",
                        in, (double)radius, (double)sc.robots[k].radius_px);
                return 2;
            }
            radius = sc.robots[k].radius_px;
        }
        if (radius == 0.0f) {
            fprintf(stderr, "%s: robots: none, so no radius: give --radius PX\n", in);
            return 2;
        }
    }
    static nspp_polygon polys[NSPP_MAX_OBSTACLES];
    for (int k = 0; k < sc.n_obstacles; k++) {
        polys[k].v = sc.obstacles[k].v;
        polys[k].n = sc.obstacles[k].n;
    }
    const nspp_map map = {{0, 0, sc.width_px, sc.height_px}, sc.circle ? NSPP_WORLD_CIRCLE : NSPP_WORLD_RECT, polys,
                          sc.n_obstacles};
    /* The planner's def as a run builds it (run_nspp.c): the fields the roadmap depends on. */
    nspp_planner_def def = nspp_planner_def_default();
    def.radius_px = radius;
    if (sc.nspp.set.margin)
        def.margin_px = sc.nspp.margin_px;
    if (sc.nspp.set.cell)
        def.cell_px = sc.nspp.cell_px;
    if (sc.nspp.set.edge_spacing)
        def.edge_spacing_px = sc.nspp.edge_spacing_px;
    if (sc.nspp.set.boundary_spacing)
        def.boundary_spacing_px = sc.nspp.boundary_spacing_px;
    if (sc.nspp.set.site_offset)
        def.site_offset_px = sc.nspp.site_offset_px;
    def.window_px = sc.nspp.set.window && sc.nspp.window_px > 0.0f ? sc.nspp.window_px : 1000.0f; /* builds the roadmap */
    nspp_planner *p = malloc(sizeof *p);
    if (!p) {
        fprintf(stderr, "testbed: --compile-map: out of memory (%zu bytes for the planner)\n", sizeof *p);
        return 3;
    }
    const nspp_status st = nspp_planner_init(p, &def, &map);
    if (st != NSPP_OK) {
        const nspp_capacity_info *c = nspp_planner_capacity(p);
        if (c->limit != NSPP_LIMIT_NONE)
            fprintf(stderr, "%s: rejected by nspp_planner_init: %s (%s: %s%lld needed, %s %ld)\n", in,
                    nspp_status_str(st), nspp_limit_what(c->limit), c->at_least ? "at least " : "",
                    (long long)c->needed, nspp_limit_name(c->limit), nspp_limit_value(c->limit));
        else
            fprintf(stderr, "%s: rejected by nspp_planner_init: %s\n", in, nspp_status_str(st));
        free(p);
        return 2;
    }
    size_t len = 0, flen = 0;
    (void)nspp_roadmap_save(&p->rm, NULL, 0, &len);
    uint8_t *blob = malloc(len ? len : 1), *fblob = NULL;
    int rc = 3;
    char tmp[1000];
    snprintf(tmp, sizeof tmp, "%s.tmp", out);
    FILE *fp = NULL;
    if (!blob || nspp_roadmap_save(&p->rm, blob, len, &len) != NSPP_OK) {
        fprintf(stderr, "testbed: --compile-map: out of memory (%zu bytes for the blob)\n", len);
        goto done;
    }
#if NSPP_PLANNER_FLOOR
    if (floor_out) { /* both written, or neither */
        (void)nspp_planner_floor_save(p, NULL, 0, &flen);
        fblob = malloc(flen ? flen : 1);
        if (!fblob || nspp_planner_floor_save(p, fblob, flen, &flen) != NSPP_OK) {
            fprintf(stderr, "testbed: --compile-map: out of memory (%zu bytes for the floor)\n", flen);
            goto done;
        }
        if (write_out(floor_out, fblob, flen, array ? write_c_floor : NULL, array, in, &sc))
            goto done;
    }
#else
    if (floor_out) {
        fprintf(stderr, "testbed: --floor: this build has no compiled floor (NSPP_GRID_EXTERNAL 0)\n");
        rc = 2;
        goto done;
    }
#endif
    fp = fopen(tmp, "wb");
    int bad = !fp;
    if (!bad)
        bad = array ? write_c_array(fp, array, in, blob, len) : fwrite(blob, 1, len, fp) != len;
    if (fp && fclose(fp))
        bad = 1;
    if (bad || rename(tmp, out)) {
        fprintf(stderr, "testbed: %s: cannot write: %s\n", out, strerror(errno));
        remove(tmp);
        if (floor_out)
            remove(floor_out);
        goto done;
    }
    printf("%s: radius %g px, margin %g px, cell %d px: %d roadmap nodes, %d links, blob %zu bytes%s; wrote %s\n", in,
           (double)def.radius_px, (double)def.margin_px, def.cell_px, p->rm.n_nodes, p->rm.n_links, len,
           array ? " (as a C array)" : "", out);
    if (floor_out)
        printf("%s: %d static sites, grid %d x %d cells: floor %zu bytes%s; wrote %s\n", in, p->n_static_sites,
               p->grid.w, p->grid.h, flen, array ? " (as a C array)" : "", floor_out);
    rc = 0;
done:
    free(fblob);
    free(blob);
    free(p);
    return rc;
}
