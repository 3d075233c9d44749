/* Animated GIF of a run's frames (giflib, Debian libgif-dev): --anim FILE. One fixed
 * 256-colour palette (6 x 6 x 6 cube + 40 greys); each frame stores only the rectangle
 * that changed since the previous one; plays once per loop, forever. */
#ifndef TB_ANIM_H
#define TB_ANIM_H

#include <stddef.h>
#include <stdint.h>

typedef struct tb_anim tb_anim;

/* Start a w x h animation in `path`, frame_s seconds per frame (rounded to GIF's
 * 1/100 s, at least 0.02 s). NULL with a message in err when the file cannot be
 * created or memory runs out. */
tb_anim *tb_anim_new(const char *path, int w, int h, float frame_s, char *err, size_t err_len);

/* Append one frame: RGBA rows, row 0 at the top (tb_render_pixels). 0, or -1 on a
 * write error (reported again by tb_anim_close). */
int tb_anim_add(tb_anim *a, const uint8_t *rgba);

/* Frames appended so far. */
int tb_anim_frames(const tb_anim *a);

/* Finish the file and free. Returns 0, or -1 with a message in err (the file is then
 * incomplete). NULL is fine. */
int tb_anim_close(tb_anim *a, char *err, size_t err_len);

#endif
