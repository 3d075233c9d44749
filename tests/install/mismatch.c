/* A caller of the two checked entry points (tests/install/run.sh builds it with other
 * capacities than the installed library's). Prints each status; exit 0 when both are
 * NSPP_OK, 3 when one is NSPP_ERR_CONFIG, 1 otherwise. */
#include <stdio.h>

#include <nspp/nspp.h>

static const nspp_point box[] = {{300, 300}, {420, 300}, {420, 380}, {300, 380}};
static const nspp_polygon obstacles[] = {{box, 4}};
static const nspp_map map = {{0, 0, 880, 880}, NSPP_WORLD_RECT, obstacles, 1};
static nspp_grid grid;
static nspp_planner planner;

int main(void)
{
    const nspp_status g = nspp_grid_init(&grid, map.bounds, 4);
    const nspp_planner_def def = nspp_planner_def_default();
    const nspp_status p = nspp_planner_init(&planner, &def, &map);
    printf("nspp_grid_init: %s\nnspp_planner_init: %s\n", nspp_status_str(g), nspp_status_str(p));
    if (g == NSPP_OK && p == NSPP_OK)
        return 0;
    return (g == NSPP_ERR_CONFIG || p == NSPP_ERR_CONFIG) ? 3 : 1;
}
