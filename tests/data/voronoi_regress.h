/* Regression data for tests/test_voronoi.c (test_voronoi_regress_*). */
/* Five sites, exact floor ties between non-adjacent circle events: processing them in
 * float order made a vertex whose circle held site 0. */
static const nspp_point voronoi_regress_event_order[5] = {{1, 7}, {6, 0}, {0, 2}, {2, 0}, {8, 2}};

/* 123 sites in [0, 2^20 - 1]^2: an edge to a far-away vertex was clipped from that
 * vertex's float position (18 px off); clipping now starts from the near end. */
static const nspp_point voronoi_regress_far_clip[123] = {
    {912101, 725498}, {670849, 435561}, {528278, 274468}, {320, 459658},
    {766987, 251080}, {616257, 138327}, {962815, 356353}, {840837, 807006},
    {389960, 785419}, {19544, 468944}, {425103, 736390}, {948576, 238426},
    {781278, 716362}, {517018, 309848}, {29194, 440998}, {54912, 796305},
    {846692, 184888}, {661192, 164853}, {870664, 482298}, {169869, 171471},
    {1022163, 485308}, {310542, 159673}, {1025858, 343194}, {890838, 886027},
    {255334, 685794}, {442184, 3470}, {436535, 40708}, {269520, 424377},
    {633406, 152718}, {88598, 149010}, {228797, 488228}, {779374, 868},
    {156493, 8986}, {340129, 250836}, {861441, 949533}, {56621, 129925},
    {195210, 53541}, {842756, 715865}, {954434, 718011}, {379858, 295660},
    {746049, 319823}, {629203, 983081}, {802451, 556180}, {52290, 1038679},
    {29663, 236923}, {108617, 605700}, {456977, 612178}, {918185, 256748},
    {30707, 52424}, {34436, 944818}, {579768, 890359}, {952272, 391558},
    {334390, 211126}, {172860, 187244}, {173570, 640774}, {113853, 479018},
    {417062, 250993}, {923667, 765091}, {837599, 170688}, {889036, 230356},
    {377936, 341397}, {788119, 114587}, {478322, 333669}, {319503, 993687},
    {806597, 131046}, {665081, 560131}, {259510, 135989}, {931474, 236984},
    {914185, 526135}, {191025, 405194}, {641152, 596141}, {586594, 771666},
    {38607, 88148}, {353497, 962293}, {431495, 415843}, {936585, 732965},
    {904074, 632362}, {347752, 493997}, {591841, 806159}, {644534, 624841},
    {39091, 228923}, {533571, 960946}, {483111, 627238}, {204948, 802054},
    {1011787, 885139}, {491899, 649495}, {593574, 373577}, {637614, 394806},
    {975852, 566408}, {755946, 883084}, {929781, 629056}, {439110, 435228},
    {796793, 738916}, {550415, 93496}, {799632, 831277}, {962673, 370545},
    {810887, 782416}, {772631, 164596}, {990767, 988037}, {171365, 1024864},
    {102033, 856125}, {856730, 926090}, {917155, 638423}, {796064, 85580},
    {777897, 388261}, {672685, 529}, {975416, 1003473}, {735369, 960777},
    {251864, 14648}, {683045, 270440}, {512577, 107758}, {1008728, 564520},
    {224732, 921653}, {789555, 625051}, {366343, 152271}, {554113, 141434},
    {322676, 114507}, {249822, 65169}, {1020383, 155535}, {293620, 168526},
    {724629, 550}, {865864, 389999}, {768306, 727896},
};

/* make fuzz, tests/data/fuzz_voronoi_border_tie.bin: these sites + 2^22 in an 8 px box.
 * Two clipped ends on the left side at y = 3.875 and 4.125 rounded to one float and the
 * border order swapped them (site 2 got site 0's corner). */
static const nspp_point voronoi_regress_border_tie[4] = {{1, 0}, {5, 1}, {4, 4}, {1, 8}};
#define VORONOI_REGRESS_BORDER_TIE_OFFSET 4194304
#define VORONOI_REGRESS_BORDER_TIE_BOX 8

/* FUZZ_VORONOI_TOP=1 make fuzz, tests/data/fuzz_voronoi_top_range_clip.bin: these sites
 * + (2^30 - 65) in a 64 px box (then inside the range): the box's left and right sides
 * were one float, two corners one vertex (Euler off by one). Now 2^30 - 65 is beyond
 * the range (NSPP_ERR_RANGE) and the top of the range (2^24 - 1 - 64) must work. */
static const nspp_point voronoi_regress_top_range_clip[3] = {{50, 58}, {3, 16}, {32, 32}};
#define VORONOI_REGRESS_TOP_RANGE_OLD_OFFSET 1073741759
#define VORONOI_REGRESS_TOP_RANGE_OFFSET (NSPP_VORONOI_COORD_LIMIT - 64)
#define VORONOI_REGRESS_TOP_RANGE_BOX 64
