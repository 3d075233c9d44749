/* Generates the C form of scenario maps (maps/NAME.json) for the tests, the benches and the
 * firmware image, so the paper's maps exist in one place.
 *
 *   gen_maps map OUT.h  maps/fig12b.json
 *       one map: its obstacles' corners in one array (pm_fig12b_v), the polygons over it
 *       (pm_fig12b[]), PM_FIG12B_N_OBSTACLES, PM_FIG12B_W, PM_FIG12B_H
 *   gen_maps table OUT.h maps/fig12a.json maps/fig12b.json ...
 *       pm_scenario pm_scenarios[] over those maps (each map's header included): name,
 *       obstacles and the robots' legs (start, goal), PM_N_SCENARIOS, pm_map()
 *
 * Only what the C form can hold is accepted: a rectangular world, integer coordinates,
 * at most PM_MAX_LEGS robots. Anything else is one line on stderr (file, JSON path,
 * what was expected) and exit status 2, and OUT.h is not written (it is written to
 * OUT.h.tmp and renamed). The testbed's loader reads the same files; test_tb_loader
 * checks that both give the same maps. */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <cJSON.h>

#define PM_MAX_LEGS 6
#define MAX_NAME 64

static const char *g_file = "";

static void die(const char *path, const char *what)
{
    fprintf(stderr, "%s: %s: %s\n", g_file, path, what);
    exit(2);
}

static char *read_file(const char *file, size_t *len)
{
    FILE *f = fopen(file, "rb");
    if (!f) {
        fprintf(stderr, "%s: cannot open: %s\n", file, strerror(errno));
        exit(2);
    }
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    for (;;) {
        if (!buf) {
            fprintf(stderr, "%s: out of memory\n", file);
            exit(2);
        }
        n += fread(buf + n, 1, cap - n - 1, f);
        if (n < cap - 1)
            break;
        cap *= 2;
        buf = realloc(buf, cap);
    }
    const int bad = ferror(f);
    fclose(f);
    if (bad) {
        fprintf(stderr, "%s: read error\n", file);
        exit(2);
    }
    buf[n] = '\0';
    *len = n;
    return buf;
}

static cJSON *parse(const char *file)
{
    size_t len;
    char *text = read_file(file, &len);
    const char *end = NULL;
    cJSON *root = cJSON_ParseWithLengthOpts(text, len + 1, &end, 1);
    if (!root) {
        int line = 1, col = 1;
        for (const char *p = text; end && p < end && *p; p++) {
            if (*p == '\n') {
                line++;
                col = 1;
            } else {
                col++;
            }
        }
        fprintf(stderr, "%s:%d:%d: not valid JSON\n", file, line, col);
        exit(2);
    }
    free(text);
    if (!cJSON_IsObject(root))
        die("$", "expected an object");
    return root;
}

static long coord(const cJSON *v, const char *path)
{
    if (!cJSON_IsNumber(v))
        die(path, "expected a number");
    const double d = v->valuedouble;
    if (!(d >= -1e9 && d <= 1e9) || (double)(long)d != d)
        die(path, "expected an integer coordinate (the C form holds integer points)");
    return (long)d;
}

/* [x, y] as two integers. */
static void point(const cJSON *a, const char *path, long *x, long *y)
{
    char p[128];
    if (!cJSON_IsArray(a) || cJSON_GetArraySize(a) != 2)
        die(path, "expected [x, y]");
    snprintf(p, sizeof p, "%s[0]", path);
    *x = coord(cJSON_GetArrayItem(a, 0), p);
    snprintf(p, sizeof p, "%s[1]", path);
    *y = coord(cJSON_GetArrayItem(a, 1), p);
}

/* The map's name: its "name" field, which must also be a C identifier. */
static void map_name(const cJSON *root, char *name)
{
    const cJSON *n = cJSON_GetObjectItemCaseSensitive(root, "name");
    if (!cJSON_IsString(n) || !n->valuestring[0] || strlen(n->valuestring) >= MAX_NAME)
        die("$.name", "expected a name of 1 to 63 characters");
    for (const char *c = n->valuestring; *c; c++)
        if (!((*c >= 'a' && *c <= 'z') || (*c >= '0' && *c <= '9') || *c == '_') ||
            (c == n->valuestring && *c >= '0' && *c <= '9'))
            die("$.name", "expected lower-case letters, digits and _ (the name becomes a C identifier)");
    strcpy(name, n->valuestring);
}

static void upper(const char *s, char *out)
{
    for (; *s; s++)
        *out++ = (*s >= 'a' && *s <= 'z') ? (char)(*s - 'a' + 'A') : *s;
    *out = '\0';
}

static FILE *open_out(const char *out, char *tmp, size_t tmp_len)
{
    snprintf(tmp, tmp_len, "%s.tmp", out);
    FILE *f = fopen(tmp, "w");
    if (!f) {
        fprintf(stderr, "%s: cannot write: %s\n", tmp, strerror(errno));
        exit(2);
    }
    return f;
}

static void close_out(FILE *f, const char *tmp, const char *out)
{
    if (ferror(f) | fclose(f) || rename(tmp, out) != 0) {
        fprintf(stderr, "%s: cannot write: %s\n", out, strerror(errno));
        remove(tmp);
        exit(2);
    }
}

static int gen_map(const char *out, const char *file)
{
    g_file = file;
    cJSON *root = parse(file);
    char name[MAX_NAME], NAME[MAX_NAME], tmp[1024];
    map_name(root, name);
    upper(name, NAME);
    const cJSON *world = cJSON_GetObjectItemCaseSensitive(root, "world");
    if (!cJSON_IsObject(world))
        die("$.world", "expected an object");
    const cJSON *shape = cJSON_GetObjectItemCaseSensitive(world, "shape");
    if (shape && !(cJSON_IsString(shape) && strcmp(shape->valuestring, "rect") == 0))
        die("$.world.shape", "expected \"rect\" (the C form holds rectangular worlds)");
    const long w = coord(cJSON_GetObjectItemCaseSensitive(world, "width"), "$.world.width");
    const long h = coord(cJSON_GetObjectItemCaseSensitive(world, "height"), "$.world.height");
    const cJSON *obs = cJSON_GetObjectItemCaseSensitive(root, "obstacles");
    if (!cJSON_IsArray(obs) || cJSON_GetArraySize(obs) < 1)
        die("$.obstacles", "expected an array of at least one obstacle");
    /* Check everything before writing anything. */
    const int n_obs = cJSON_GetArraySize(obs);
    char path[128];
    for (int i = 0; i < n_obs; i++) {
        snprintf(path, sizeof path, "$.obstacles[%d].polygon", i);
        const cJSON *poly = cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(obs, i), "polygon");
        if (!cJSON_IsArray(poly) || cJSON_GetArraySize(poly) < 3)
            die(path, "expected an array of at least 3 corners");
        for (int k = 0; k < cJSON_GetArraySize(poly); k++) {
            char pk[160];
            long x, y;
            snprintf(pk, sizeof pk, "%s[%d]", path, k);
            point(cJSON_GetArrayItem(poly, k), pk, &x, &y);
        }
    }
    FILE *f = open_out(out, tmp, sizeof tmp);
    fprintf(f, "/* Generated by tools/gen_maps.c from %s: do not edit. */\n", file);
    fprintf(f, "#ifndef PM_MAP_%s_H\n#define PM_MAP_%s_H\n\n#include <nspp/planner.h>\n\n", NAME, NAME);
    fprintf(f, "#define PM_%s_W %ld\n#define PM_%s_H %ld\n#define PM_%s_N_OBSTACLES %d\n\n", NAME, w, NAME, h, NAME,
            n_obs);
    fprintf(f, "static const nspp_point pm_%s_v[] = {\n", name);
    for (int i = 0; i < n_obs; i++) {
        const cJSON *poly = cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(obs, i), "polygon");
        fprintf(f, "   ");
        for (int k = 0; k < cJSON_GetArraySize(poly); k++) {
            long x, y;
            point(cJSON_GetArrayItem(poly, k), "", &x, &y);
            fprintf(f, " {%ld, %ld},", x, y);
        }
        fprintf(f, "\n");
    }
    fprintf(f, "};\nstatic const nspp_polygon pm_%s[PM_%s_N_OBSTACLES] = {\n", name, NAME);
    int at = 0;
    for (int i = 0; i < n_obs; i++) {
        const int n = cJSON_GetArraySize(cJSON_GetObjectItemCaseSensitive(cJSON_GetArrayItem(obs, i), "polygon"));
        fprintf(f, "    {pm_%s_v + %d, %d},\n", name, at, n);
        at += n;
    }
    fprintf(f, "};\n\n#endif\n");
    close_out(f, tmp, out);
    cJSON_Delete(root);
    return 0;
}

static int gen_table(const char *out, int n_files, char **files)
{
    char tmp[1024];
    /* Check every file before writing anything. */
    for (int m = 0; m < n_files; m++) {
        g_file = files[m];
        cJSON *root = parse(files[m]);
        char name[MAX_NAME];
        map_name(root, name);
        const cJSON *robots = cJSON_GetObjectItemCaseSensitive(root, "robots");
        if (!cJSON_IsArray(robots) || cJSON_GetArraySize(robots) < 1 || cJSON_GetArraySize(robots) > PM_MAX_LEGS)
            die("$.robots", "expected an array of 1 to 6 robots (one leg each)");
        cJSON_Delete(root);
    }
    FILE *f = open_out(out, tmp, sizeof tmp);
    fprintf(f, "/* Generated by tools/gen_maps.c from");
    for (int m = 0; m < n_files; m++)
        fprintf(f, " %s", files[m]);
    fprintf(f, ": do not edit.\n * The maps and their robots' legs (start, goal) for the planner tests and bench. */\n");
    fprintf(f, "#ifndef PM_PAPER_MAPS_H\n#define PM_PAPER_MAPS_H\n\n#include <nspp/planner.h>\n\n");
    for (int m = 0; m < n_files; m++) {
        g_file = files[m];
        cJSON *root = parse(files[m]);
        char name[MAX_NAME];
        map_name(root, name);
        fprintf(f, "#include \"maps/%s.h\"\n", name);
        cJSON_Delete(root);
    }
    fprintf(f, "\ntypedef struct pm_scenario {\n    const char *name;\n    int32_t w, h;\n"
               "    const nspp_polygon *obstacles;\n    int n_obstacles;\n    int n_legs;\n"
               "    nspp_point leg[%d][2]; /* start, goal */\n} pm_scenario;\n\n",
            PM_MAX_LEGS);
    fprintf(f, "static const pm_scenario pm_scenarios[] = {\n");
    for (int m = 0; m < n_files; m++) {
        g_file = files[m];
        cJSON *root = parse(files[m]);
        char name[MAX_NAME], NAME[MAX_NAME], path[64];
        map_name(root, name);
        upper(name, NAME);
        const cJSON *robots = cJSON_GetObjectItemCaseSensitive(root, "robots");
        const int n = cJSON_GetArraySize(robots);
        fprintf(f, "    {\"%s\", PM_%s_W, PM_%s_H, pm_%s, PM_%s_N_OBSTACLES, %d,\n     {", name, NAME, NAME, name, NAME,
                n);
        for (int r = 0; r < n; r++) {
            const cJSON *rob = cJSON_GetArrayItem(robots, r);
            long sx, sy, gx, gy;
            snprintf(path, sizeof path, "$.robots[%d].start", r);
            point(cJSON_GetObjectItemCaseSensitive(rob, "start"), path, &sx, &sy);
            snprintf(path, sizeof path, "$.robots[%d].goal", r);
            point(cJSON_GetObjectItemCaseSensitive(rob, "goal"), path, &gx, &gy);
            fprintf(f, "%s{{%ld, %ld}, {%ld, %ld}}", r ? ", " : "", sx, sy, gx, gy);
        }
        fprintf(f, "}},\n");
        cJSON_Delete(root);
    }
    fprintf(f, "};\n#define PM_N_SCENARIOS ((int)(sizeof pm_scenarios / sizeof pm_scenarios[0]))\n\n");
    fprintf(f, "static inline nspp_map pm_map(const pm_scenario *s)\n{\n"
               "    nspp_map m = {{0, 0, s->w, s->h}, NSPP_WORLD_RECT, s->obstacles, s->n_obstacles};\n"
               "    return m;\n}\n\n#endif\n");
    close_out(f, tmp, out);
    return 0;
}

int main(int argc, char **argv)
{
    if (argc == 4 && strcmp(argv[1], "map") == 0)
        return gen_map(argv[2], argv[3]);
    if (argc >= 4 && strcmp(argv[1], "table") == 0)
        return gen_table(argv[2], argc - 3, argv + 3);
    fprintf(stderr, "usage: gen_maps map OUT.h MAP.json | gen_maps table OUT.h MAP.json...\n");
    return 2;
}
