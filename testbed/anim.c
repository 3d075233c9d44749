/* Animated GIF writer (see anim.h). */
#include "anim.h"

#include <errno.h>
#include <fcntl.h>
#include <stdbool.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <gif_lib.h>

#define TB_ANIM_CUBE 6          /* levels per channel of the colour cube */
#define TB_ANIM_GREYS 40        /* grey ramp after the cube: 216 + 40 = 256 colours */
#define TB_ANIM_GREY_SPREAD 12  /* channels this close count as grey */

struct tb_anim {
    GifFileType *gif;
    int w, h;
    int delay_cs;
    int frames;
    int failed;
    GifByteType *cur, *prev; /* palette indices of this and the previous frame */
};

static void palette(GifColorType *c)
{
    int k = 0;
    for (int r = 0; r < TB_ANIM_CUBE; r++)
        for (int g = 0; g < TB_ANIM_CUBE; g++)
            for (int b = 0; b < TB_ANIM_CUBE; b++, k++) {
                c[k].Red = (GifByteType)(r * 255 / (TB_ANIM_CUBE - 1));
                c[k].Green = (GifByteType)(g * 255 / (TB_ANIM_CUBE - 1));
                c[k].Blue = (GifByteType)(b * 255 / (TB_ANIM_CUBE - 1));
            }
    for (int i = 0; i < TB_ANIM_GREYS; i++, k++)
        c[k].Red = c[k].Green = c[k].Blue = (GifByteType)(i * 255 / (TB_ANIM_GREYS - 1));
}

static GifByteType index_of(const uint8_t *p)
{
    const int r = p[0], g = p[1], b = p[2];
    const int hi = r > g ? (r > b ? r : b) : (g > b ? g : b);
    const int lo = r < g ? (r < b ? r : b) : (g < b ? g : b);
    if (hi - lo <= TB_ANIM_GREY_SPREAD) /* greys get the finer ramp (backgrounds, margins) */
        return (GifByteType)(TB_ANIM_CUBE * TB_ANIM_CUBE * TB_ANIM_CUBE +
                             ((r + g + b) * (TB_ANIM_GREYS - 1) + 3 * 127) / (3 * 255));
    const int q = TB_ANIM_CUBE - 1;
    return (GifByteType)((((r * q + 127) / 255) * TB_ANIM_CUBE + (g * q + 127) / 255) * TB_ANIM_CUBE +
                         (b * q + 127) / 255);
}

tb_anim *tb_anim_new(const char *path, int w, int h, float frame_s, char *err, size_t err_len)
{
    tb_anim *a = calloc(1, sizeof *a);
    if (!a || w < 1 || h < 1) {
        snprintf(err, err_len, "%s: out of memory", path);
        free(a);
        return NULL;
    }
    a->w = w;
    a->h = h;
    a->delay_cs = (int)(frame_s * 100.0f + 0.5f);
    if (a->delay_cs < 2)
        a->delay_cs = 2; /* browsers slow anything faster down to 0.1 s */
    a->cur = malloc((size_t)w * (size_t)h);
    a->prev = malloc((size_t)w * (size_t)h);
    int e = 0;
    /* open() rather than EGifOpenFileName, which creates the file readable by its owner only. */
    const int fd = a->cur && a->prev ? open(path, O_WRONLY | O_CREAT | O_TRUNC, 0666) : -1;
    a->gif = fd >= 0 ? EGifOpenFileHandle(fd, &e) : NULL;
    if (!a->gif) {
        const char *why = !a->cur || !a->prev ? "out of memory" : fd < 0 ? strerror(errno) : GifErrorString(e);
        snprintf(err, err_len, "%s: cannot create: %s", path, why);
        if (fd >= 0)
            close(fd);
        free(a->cur);
        free(a->prev);
        free(a);
        return NULL;
    }
    GifColorType colours[256];
    palette(colours);
    ColorMapObject *map = GifMakeMapObject(256, colours);
    EGifSetGifVersion(a->gif, true);
    if (!map || EGifPutScreenDesc(a->gif, w, h, 8, 0, map) == GIF_ERROR)
        a->failed = 1;
    GifFreeMapObject(map);
    /* Loop forever (the Netscape application extension). */
    static const GifByteType app[] = "NETSCAPE2.0";
    static const GifByteType loop[] = {1, 0, 0};
    if (!a->failed && (EGifPutExtensionLeader(a->gif, APPLICATION_EXT_FUNC_CODE) == GIF_ERROR ||
                       EGifPutExtensionBlock(a->gif, 11, app) == GIF_ERROR ||
                       EGifPutExtensionBlock(a->gif, 3, loop) == GIF_ERROR ||
                       EGifPutExtensionTrailer(a->gif) == GIF_ERROR))
        a->failed = 1;
    return a;
}

int tb_anim_add(tb_anim *a, const uint8_t *rgba)
{
    if (a->failed)
        return -1;
    const int w = a->w, h = a->h;
    for (long k = 0; k < (long)w * h; k++)
        a->cur[k] = index_of(rgba + 4 * k);
    /* Only the rectangle that changed (the first frame: all of it). */
    int x0 = 0, y0 = 0, x1 = w - 1, y1 = h - 1;
    if (a->frames > 0) {
        x0 = w;
        y0 = h;
        x1 = y1 = -1;
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++)
                if (a->cur[(long)y * w + x] != a->prev[(long)y * w + x]) {
                    x0 = x < x0 ? x : x0;
                    x1 = x > x1 ? x : x1;
                    y0 = y < y0 ? y : y0;
                    y1 = y > y1 ? y : y1;
                }
        if (x1 < 0) /* nothing changed: one unchanged pixel keeps the frame and its delay */
            x0 = x1 = y0 = y1 = 0;
    }
    GraphicsControlBlock gcb;
    gcb.DisposalMode = DISPOSE_DO_NOT;
    gcb.UserInputFlag = false;
    gcb.DelayTime = a->delay_cs;
    gcb.TransparentColor = NO_TRANSPARENT_COLOR;
    GifByteType ext[4];
    EGifGCBToExtension(&gcb, ext);
    if (EGifPutExtension(a->gif, GRAPHICS_EXT_FUNC_CODE, 4, ext) == GIF_ERROR ||
        EGifPutImageDesc(a->gif, x0, y0, x1 - x0 + 1, y1 - y0 + 1, false, NULL) == GIF_ERROR) {
        a->failed = 1;
        return -1;
    }
    for (int y = y0; y <= y1; y++)
        if (EGifPutLine(a->gif, a->cur + (long)y * w + x0, x1 - x0 + 1) == GIF_ERROR) {
            a->failed = 1;
            return -1;
        }
    GifByteType *t = a->prev;
    a->prev = a->cur;
    a->cur = t;
    a->frames++;
    return 0;
}

int tb_anim_frames(const tb_anim *a) { return a ? a->frames : 0; }

int tb_anim_close(tb_anim *a, char *err, size_t err_len)
{
    if (!a)
        return 0;
    int e = 0;
    int rc = a->failed ? -1 : 0;
    if (EGifCloseFile(a->gif, &e) == GIF_ERROR)
        rc = -1;
    if (rc)
        snprintf(err, err_len, "cannot write the animation: %s", e ? GifErrorString(e) : "write error");
    free(a->cur);
    free(a->prev);
    free(a);
    return rc;
}
