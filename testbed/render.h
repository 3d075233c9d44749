/* Off-screen frames: OSMesa (software GL) draws, libpng writes. Pixels are the
 * scenario's pixels (x right, y down), one frame is width x height of the world. */
#ifndef TB_RENDER_H
#define TB_RENDER_H

#include <stdint.h>
#include <nspp/types.h>
#include "scenario.h"

typedef struct tb_frame_robot {
    nspp_vec pos;
    float heading_rad;
    float radius_px;
    int number;               /* printed above the robot: its priority */
    nspp_vec goal;            /* current leg's goal (a small cross) */
    nspp_vec start;           /* start (a small square) when show_start */
    int show_start;
    const nspp_point *path;   /* planned path, may be NULL */
    int path_n;
    const nspp_vec *trail;    /* positions so far, may be NULL */
    int trail_n;
    float sector_r_px;        /* 0: no sector drawn */
    float sector_half_rad;    /* half-angle Theta */
    int waiting;              /* drawn with a hollow body */
    int arrived;
} tb_frame_robot;

typedef struct tb_frame {
    const tb_frame_robot *robots;
    int n_robots;
    const nspp_disk *movers;
    int n_movers;
    /* GVD of one robot (navigation links and points) and the disks in its view. */
    int view_number;          /* 0: none */
    const nspp_vec *gvd_edges; /* 2 * n_gvd_edges endpoints */
    int n_gvd_edges;
    const nspp_vec *nav;
    int n_nav;
    const nspp_disk *view_disks;
    int n_view_disks;
    float view_dilate_px;     /* view disks are drawn dilated by this */
    int collisions;           /* the counter in the top-left corner (paper Fig. 9a) */
    float time_s;
    int final_picture;        /* 1: trajectories only (paper Fig. 9d) */
} tb_frame;

typedef struct tb_renderer tb_renderer;

/* A renderer for one scenario: the world size, its obstacles (decomposed once into
 * convex pieces) and their margin `dilate_px` (robot radius + nspp margin). NULL when
 * OSMesa cannot make a context (message in err). */
tb_renderer *tb_render_new(const tb_scenario *sc, float dilate_px, char *err, size_t err_len);
void tb_render_free(tb_renderer *r);

/* Draw one frame. Afterwards tb_render_pixels gives RGBA rows, row 0 at the top. */
void tb_render_frame(tb_renderer *r, const tb_frame *f);
const uint8_t *tb_render_pixels(const tb_renderer *r, int *w, int *h);

/* Write the last frame as an 8-bit RGB PNG. 0 on success, -1 on an I/O error. */
int tb_render_write_png(const tb_renderer *r, const char *path);

/* Colour of robot number n (1-based), 0..255 per channel: the renderer's palette. */
void tb_render_robot_rgb(int number, uint8_t rgb[3]);

#endif
