/* Paper-like 880 x 880 maps for the planner tests and bench (copied by hand from
 * maps/fig9.json and maps/fig12{a,b,c,d}.json; test_tb_loader checks they are the same).
 * Start/goal pairs are the scenarios' robot legs. Header-only data, included by
 * tests/test_planner.c and bench/bench_planner.c. */
#ifndef PLANNER_MAPS_H
#define PLANNER_MAPS_H

#include <nspp/planner.h>

static const nspp_point pm_fig12a_0[] = {{150, 360}, {300, 360}, {300, 500}, {150, 500}};
static const nspp_point pm_fig12a_1[] = {{380, 330}, {500, 330}, {540, 470}, {420, 520}};
static const nspp_point pm_fig12a_2[] = {{610, 380}, {740, 380}, {740, 480}, {610, 480}};
static const nspp_polygon pm_fig12a[] = {{pm_fig12a_0, 4}, {pm_fig12a_1, 4}, {pm_fig12a_2, 4}};

#define PM_BOX(name, x0, y0, x1, y1) static const nspp_point name[] = {{x0, y0}, {x1, y0}, {x1, y1}, {x0, y1}}
PM_BOX(pm_fig12b_0, 120, 220, 230, 290);
PM_BOX(pm_fig12b_1, 360, 220, 470, 290);
PM_BOX(pm_fig12b_2, 600, 220, 710, 290);
PM_BOX(pm_fig12b_3, 230, 400, 340, 470);
PM_BOX(pm_fig12b_4, 470, 400, 580, 470);
PM_BOX(pm_fig12b_5, 710, 400, 820, 470);
PM_BOX(pm_fig12b_6, 120, 580, 230, 650);
PM_BOX(pm_fig12b_7, 360, 580, 470, 650);
PM_BOX(pm_fig12b_8, 600, 580, 710, 650);
static const nspp_polygon pm_fig12b[] = {{pm_fig12b_0, 4}, {pm_fig12b_1, 4}, {pm_fig12b_2, 4},
                                         {pm_fig12b_3, 4}, {pm_fig12b_4, 4}, {pm_fig12b_5, 4},
                                         {pm_fig12b_6, 4}, {pm_fig12b_7, 4}, {pm_fig12b_8, 4}};

static const nspp_point pm_fig12c_0[] = {{220, 300}, {300, 300}, {300, 500}, {580, 500}, {580, 300},
                                         {660, 300}, {660, 580}, {440, 640}, {220, 580}};
static const nspp_polygon pm_fig12c[] = {{pm_fig12c_0, 9}};

static const nspp_point pm_fig12d_0[] = {{0, 380}, {340, 380}, {340, 320}, {380, 320}, {380, 480}, {0, 480}};
static const nspp_point pm_fig12d_1[] = {{500, 320}, {540, 320}, {540, 380}, {880, 380}, {880, 480}, {500, 480}};
static const nspp_polygon pm_fig12d[] = {{pm_fig12d_0, 6}, {pm_fig12d_1, 6}};

static const nspp_point pm_fig9_0[] = {{200, 180}, {320, 180}, {320, 260}, {200, 260}};
static const nspp_point pm_fig9_1[] = {{520, 150}, {660, 170}, {580, 280}};
static const nspp_point pm_fig9_2[] = {{120, 420}, {230, 420}, {230, 520}, {120, 520}};
static const nspp_point pm_fig9_3[] = {{400, 380}, {500, 390}, {520, 470}, {450, 520}, {380, 470}};
static const nspp_point pm_fig9_4[] = {{620, 400}, {700, 400}, {700, 560}, {620, 560}};
static const nspp_point pm_fig9_5[] = {{250, 640}, {380, 620}, {360, 720}, {240, 700}};
static const nspp_point pm_fig9_6[] = {{360, 60}, {470, 80}, {400, 130}};
static const nspp_polygon pm_fig9[] = {{pm_fig9_0, 4}, {pm_fig9_1, 3}, {pm_fig9_2, 4}, {pm_fig9_3, 5},
                                       {pm_fig9_4, 4}, {pm_fig9_5, 4}, {pm_fig9_6, 3}};

typedef struct pm_scenario {
    const char *name;
    const nspp_polygon *obstacles;
    int n_obstacles;
    int n_legs;
    nspp_point leg[6][2]; /* start, goal */
} pm_scenario;

#define PM_COLUMNS {{{126, 60}, {126, 820}}, {{251, 60}, {251, 820}}, {{377, 60}, {377, 820}}, \
                    {{503, 60}, {503, 820}}, {{629, 60}, {629, 820}}, {{754, 60}, {754, 820}}}

static const pm_scenario pm_scenarios[] = {
    {"fig12a", pm_fig12a, 3, 6, PM_COLUMNS},
    {"fig12b", pm_fig12b, 9, 6, PM_COLUMNS},
    {"fig12c", pm_fig12c, 1, 5,
     {{{147, 60}, {147, 820}}, {{293, 60}, {293, 820}}, {{440, 60}, {440, 820}}, {{587, 60}, {587, 820}},
      {{733, 60}, {733, 820}}}},
    {"fig12d", pm_fig12d, 2, 6, PM_COLUMNS},
    {"fig9", pm_fig9, 7, 3, {{{80, 80}, {800, 800}}, {{800, 200}, {200, 800}}, {{800, 440}, {440, 800}}}},
};
#define PM_N_SCENARIOS ((int)(sizeof pm_scenarios / sizeof pm_scenarios[0]))

static nspp_map pm_map(const pm_scenario *s)
{
    nspp_map m = {{0, 0, 880, 880}, NSPP_WORLD_RECT, s->obstacles, s->n_obstacles};
    return m;
}

#endif
