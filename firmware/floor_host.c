/* Host check of the warehouse-floor image (firmware/floor.mk, docs/firmware.md#a-real-floor):
 * built for the host at the configuration the blobs were compiled with (the whole floor
 * in RAM: FWFLOOR_HOST_CAPS), it builds the windowed planner of the floor from its map
 * (grid, static sites, roadmap: nothing loaded), checks that its roadmap and floor blobs
 * are byte for byte the ones the image links, and plans the image's leg. It prints the
 * same "path" lines as floor_app.c; `make firmware` compares the two. Exit 1 on any
 * difference or failed call. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "floor_common.h"

int main(void)
{
    nspp_planner *p = malloc(sizeof *p);
    static uint8_t rblob[fwfloor_LEN], fblob[fwfloor_floor_LEN];
    if (!p)
        return 1;
    const nspp_planner_def def = fw_floor_planner_def();
    nspp_status st = nspp_planner_init(p, &def, &fwfloor_map);
    size_t rlen = 0, flen = 0;
    if (st != NSPP_OK || nspp_roadmap_save(&p->rm, rblob, sizeof rblob, &rlen) != NSPP_OK ||
        nspp_planner_floor_save(p, fblob, sizeof fblob, &flen) != NSPP_OK) {
        fprintf(stderr, "floor_host: init or save failed (%s)\n", nspp_status_str(st));
        return 1;
    }
    if (rlen != fwfloor_LEN || memcmp(rblob, fwfloor, rlen) || flen != fwfloor_floor_LEN ||
        memcmp(fblob, fwfloor_floor, flen)) {
        fprintf(stderr, "floor_host: the blobs the image links are not this build's\n");
        return 1;
    }
    static nspp_path path;
    const nspp_view view = {NULL, 0, NULL};
    st = nspp_planner_plan(p, &view, fwfloor_start[FW_FLOOR_LEG], fwfloor_goal[FW_FLOOR_LEG], &path);
    if (st != NSPP_OK) {
        fprintf(stderr, "floor_host: plan failed (%s)\n", nspp_status_str(st));
        return 1;
    }
    const nspp_planner_stats *s = nspp_planner_stats_get(p);
    printf("path status 0 spliced %d windowed %d sites %d exits %d points %d\n", s->spliced, s->windowed, s->n_sites,
           s->n_exits, path.n);
    for (int i = 0; i < path.n; i++)
        printf("path-pt %ld %ld\n", (long)path.p[i].x, (long)path.p[i].y);
    printf("path-hash 0x%08lx\n", (unsigned long)fw_floor_path_hash(&path));
    printf("floor_host: blobs equal this build's (%zu + %zu B); %d roadmap nodes, %d static sites\n", rlen, flen,
           p->rm.n_nodes, p->n_static_sites);
    free(p);
    return 0;
}
