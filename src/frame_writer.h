/* frame_writer: PNG frames, written by worker threads while the simulation goes on.
 *
 * frame_png_write is THE frame encoder (render_write_png calls it too): 8-bit RGB, zlib
 * level FRAME_PNG_ZLIB_LEVEL, no row filters, deterministic bytes; a new file only
 * (O_EXCL|O_NOFOLLOW, output_create_file). A FrameWriter copies each frame's pixels into one
 * of its slots and returns; its threads (libpng state per call, so per thread) encode and
 * write them, so that PNG encoding overlaps drawing. The files are the very bytes the
 * single-thread path writes (tests/test_render.c checks it). */
#ifndef ELBOW_FRAME_WRITER_H
#define ELBOW_FRAME_WRITER_H

#include "errors.h"

/* zlib level of every frame: fast; the frames are flat-shaded and compress well anyway */
#define FRAME_PNG_ZLIB_LEVEL 3

/* box filter of a supersampled RGBA buffer into a frame: src is (f*w) x (f*h) RGBA, dst w x h
 * RGBA; each dst channel (R, G, B) is the rounded mean of its f x f source samples,
 * (sum + f*f/2) / (f*f) in integers, and dst alpha is 255 (the source alpha is ignored).
 * f = 1 only sets dst alpha (src may then be dst). f = 2 runs on SSE2 where the compiler
 * targets it (every x86-64), with the same integer result as the plain loop. */
void frame_box_filter(const unsigned char *src, int f, int w, int h, unsigned char *dst);
/* the same for the output pixels x0 <= x < x1, y0 <= y < y1 only (clipped to the frame); the
 * others of dst are left as they are */
void frame_box_filter_rect(const unsigned char *src, int f, int w, int h, unsigned char *dst, int x0, int y0, int x1,
                           int y1);

/* rgba: w*h*4 bytes, top row first; 0, or ELBOW_EXIT_OUTPUT / ELBOW_EXIT_RENDER with the path */
int frame_png_write(const unsigned char *rgba, int w, int h, const char *path, ElbowError *err);

typedef struct FrameWriter FrameWriter;

/* threads encoders (>= 1) sharing slots (>= threads) frame buffers of w x h */
FrameWriter *frame_writer_create(int w, int h, int threads, int slots, ElbowError *err);
/* queues a copy of rgba to be written to path (a free slot is waited for); -1 once a write
 * failed (frame_writer_finish says which) */
int frame_writer_submit(FrameWriter *fw, const unsigned char *rgba, const char *path);
/* waits for every queued frame; 0 or the first failure */
int frame_writer_finish(FrameWriter *fw, ElbowError *err);
/* finishes (ignoring failures) and frees; NULL is fine */
void frame_writer_destroy(FrameWriter *fw);

#endif
