/* PNG frames on worker threads (see frame_writer.h). */
#include "frame_writer.h"

#include <errno.h>
#include <png.h>
#include <stdint.h>
#include <pthread.h>
#include <setjmp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "model.h" /* ELBOW_PATH_MAX */
#include "output.h"

#ifdef __SSE2__
#include <emmintrin.h>
#endif

/* ------------------------------------------------------------- box filter --- */

/* The box filter over output pixels x0 <= x < x1, y0 <= y < y1 of a frame of w pixels a row
 * (the source has f*w samples a row). */

/* f x f means with f a compile-time constant (the division becomes a multiply) */
static inline __attribute__((always_inline)) void box_filter_const(const unsigned char *restrict src, const int f, int w,
                                                                   int x0, int y0, int x1, int y1,
                                                                   unsigned char *restrict dst) {
    const size_t sw = (size_t)w * (size_t)f; /* [px] source row */
    const unsigned n = (unsigned)(f * f);
    for (int y = y0; y < y1; y++) {
        const unsigned char *row = src + (size_t)y * (size_t)f * sw * 4;
        unsigned char *d = dst + (size_t)y * (size_t)w * 4;
        for (int x = x0; x < x1; x++) {
            unsigned r = n / 2, g = n / 2, b = n / 2;
            for (int j = 0; j < f; j++) {
                const unsigned char *p = row + ((size_t)j * sw + (size_t)x * (size_t)f) * 4;
                for (int i = 0; i < f; i++, p += 4) {
                    r += p[0];
                    g += p[1];
                    b += p[2];
                }
            }
            d[4 * x] = (unsigned char)(r / n);
            d[4 * x + 1] = (unsigned char)(g / n);
            d[4 * x + 2] = (unsigned char)(b / n);
            d[4 * x + 3] = 255;
        }
    }
}

/* f = 2: four output pixels per step from two 8-pixel source rows, in 16-bit lanes
 * ((a + b + c + d + 2) >> 2 per channel, as the plain loop); the row's tail in the plain loop */
static void box_filter_2(const unsigned char *restrict src, int w, int x0, int y0, int x1, int y1,
                         unsigned char *restrict dst) {
#ifdef __SSE2__
    const size_t sw = (size_t)w * 2;
    const __m128i zero = _mm_setzero_si128(), two = _mm_set1_epi16(2), alpha = _mm_set1_epi32((int)0xFF000000u);
    for (int y = y0; y < y1; y++) {
        const unsigned char *r0 = src + (size_t)(2 * y) * sw * 4, *r1 = r0 + sw * 4;
        unsigned char *d = dst + (size_t)y * (size_t)w * 4;
        int x = x0;
        for (; x + 4 <= x1; x += 4) {
            const __m128i a0 = _mm_loadu_si128((const __m128i *)(r0 + 8 * x));
            const __m128i a1 = _mm_loadu_si128((const __m128i *)(r0 + 8 * x + 16));
            const __m128i b0 = _mm_loadu_si128((const __m128i *)(r1 + 8 * x));
            const __m128i b1 = _mm_loadu_si128((const __m128i *)(r1 + 8 * x + 16));
            /* vertical sums of source pixels 0-1, 2-3, 4-5, 6-7 (two pixels of 4 lanes each) */
            const __m128i s0 = _mm_add_epi16(_mm_unpacklo_epi8(a0, zero), _mm_unpacklo_epi8(b0, zero));
            const __m128i s1 = _mm_add_epi16(_mm_unpackhi_epi8(a0, zero), _mm_unpackhi_epi8(b0, zero));
            const __m128i s2 = _mm_add_epi16(_mm_unpacklo_epi8(a1, zero), _mm_unpacklo_epi8(b1, zero));
            const __m128i s3 = _mm_add_epi16(_mm_unpackhi_epi8(a1, zero), _mm_unpackhi_epi8(b1, zero));
            /* horizontal pairs: output pixels 0-1 and 2-3 */
            __m128i o0 = _mm_add_epi16(_mm_unpacklo_epi64(s0, s1), _mm_unpackhi_epi64(s0, s1));
            __m128i o1 = _mm_add_epi16(_mm_unpacklo_epi64(s2, s3), _mm_unpackhi_epi64(s2, s3));
            o0 = _mm_srli_epi16(_mm_add_epi16(o0, two), 2);
            o1 = _mm_srli_epi16(_mm_add_epi16(o1, two), 2);
            _mm_storeu_si128((__m128i *)(d + 4 * x), _mm_or_si128(_mm_packus_epi16(o0, o1), alpha));
        }
        for (; x < x1; x++) {
            for (int c = 0; c < 3; c++)
                d[4 * x + c] = (unsigned char)((r0[8 * x + c] + r0[8 * x + 4 + c] + r1[8 * x + c] + r1[8 * x + 4 + c] + 2) >> 2);
            d[4 * x + 3] = 255;
        }
    }
#else
    box_filter_const(src, 2, w, x0, y0, x1, y1, dst);
#endif
}

void frame_box_filter_rect(const unsigned char *src, int f, int w, int h, unsigned char *dst, int x0, int y0, int x1,
                           int y1) {
    if (x0 < 0) x0 = 0;
    if (y0 < 0) y0 = 0;
    if (x1 > w) x1 = w;
    if (y1 > h) y1 = h;
    if (x1 <= x0 || y1 <= y0) return;
    switch (f) {
    case 1:
        for (int y = y0; y < y1; y++) {
            const size_t o = ((size_t)y * (size_t)w + (size_t)x0) * 4, npx = (size_t)(x1 - x0);
            if (src != dst) memcpy(dst + o, src + o, npx * 4);
            for (size_t k = 0; k < npx; k++) dst[o + 4 * k + 3] = 255;
        }
        return;
    case 2: box_filter_2(src, w, x0, y0, x1, y1, dst); return;
    case 3: box_filter_const(src, 3, w, x0, y0, x1, y1, dst); return;
    case 4: box_filter_const(src, 4, w, x0, y0, x1, y1, dst); return;
    default: {
        /* any other factor (render.c caps it at 4): the same mean, f at run time */
        const size_t sw = (size_t)w * (size_t)f;
        const unsigned n = (unsigned)(f * f);
        for (int y = y0; y < y1; y++)
            for (int x = x0; x < x1; x++) {
                unsigned acc[3] = {n / 2, n / 2, n / 2};
                for (int j = 0; j < f; j++)
                    for (int i = 0; i < f; i++)
                        for (int c = 0; c < 3; c++)
                            acc[c] += src[(((size_t)y * (size_t)f + (size_t)j) * sw + (size_t)x * (size_t)f + (size_t)i) * 4 + (size_t)c];
                unsigned char *d = dst + ((size_t)y * (size_t)w + (size_t)x) * 4;
                for (int c = 0; c < 3; c++) d[c] = (unsigned char)(acc[c] / n);
                d[3] = 255;
            }
    }
    }
}

void frame_box_filter(const unsigned char *src, int f, int w, int h, unsigned char *dst) {
    frame_box_filter_rect(src, f, w, h, dst, 0, 0, w, h);
}

/* ------------------------------------------------------------------- PNG --- */

typedef struct {
    jmp_buf jmp;
    char msg[256];
    int err_no; /* errno when libpng gave up (its write callback failed) */
} PngErr;

/* libpng error callback: keep the message, jump back to frame_png_write */
static void png_on_error(png_structp png, png_const_charp msg) {
    PngErr *pe = png_get_error_ptr(png);
    pe->err_no = errno;
    snprintf(pe->msg, sizeof pe->msg, "%s", msg);
    longjmp(pe->jmp, 1);
}

/* libpng warnings are not worth a message */
static void png_on_warning(png_structp png, png_const_charp msg) {
    (void)png;
    (void)msg;
}

int frame_png_write(const unsigned char *rgba, int w, int h, const char *path, ElbowError *err) {
    /* a new file only: never over an existing name, never through a symlink */
    FILE *f = output_fopen_new(path);
    if (!f)
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "render: cannot create frame '%s': %s", path, strerror(errno));
    unsigned char *row = malloc((size_t)w * 3);
    PngErr pe;
    pe.msg[0] = '\0';
    pe.err_no = 0;
    png_structp png = row ? png_create_write_struct(PNG_LIBPNG_VER_STRING, &pe, png_on_error, png_on_warning) : NULL;
    png_infop info = png ? png_create_info_struct(png) : NULL;
    if (!info) {
        if (png) png_destroy_write_struct(&png, NULL);
        free(row);
        fclose(f);
        unlink(path);
        return elbow_fail(err, ELBOW_EXIT_RENDER, "render: out of memory writing '%s'", path);
    }
    if (setjmp(pe.jmp)) {
        png_destroy_write_struct(&png, &info);
        free(row);
        fclose(f);
        unlink(path);
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "render: writing frame '%s' failed: %s%s%s", path, pe.msg,
                          pe.err_no ? ": " : "", pe.err_no ? strerror(pe.err_no) : "");
    }
    png_init_io(png, f);
    /* fast zlib level: frames are flat-shaded-ish and compress well anyway */
    png_set_compression_level(png, FRAME_PNG_ZLIB_LEVEL);
    /* no row filters: halves the encoding time of these flat-shaded frames for ~10% larger
     * files (bench/results.md), still deterministic */
    png_set_filter(png, 0, PNG_FILTER_NONE);
    png_set_IHDR(png, info, (png_uint_32)w, (png_uint_32)h, 8, PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    png_write_info(png, info);
    for (int y = 0; y < h; y++) {
        const unsigned char *src = rgba + (size_t)y * (size_t)w * 4;
        for (int x = 0; x < w; x++) {
            row[3 * x] = src[4 * x];
            row[3 * x + 1] = src[4 * x + 1];
            row[3 * x + 2] = src[4 * x + 2];
        }
        png_write_row(png, row);
    }
    png_write_end(png, NULL);
    png_destroy_write_struct(&png, &info);
    free(row);
    ElbowError werr = {0, ""};
    if (output_fclose_checked(f, path, &werr)) {
        unlink(path);
        return elbow_fail(err, ELBOW_EXIT_OUTPUT, "render: writing frame %s", werr.msg);
    }
    return 0;
}

/* ------------------------------------------------------------- the writer --- */

typedef struct {
    unsigned char *rgba;           /* w*h*4 */
    char path[ELBOW_PATH_MAX + 256];
    int state;                     /* 0 free, 1 queued, 2 being written, 3 being filled */
    long seq;                      /* submission order */
} Slot;

struct FrameWriter {
    int w, h, nthreads, nslots;
    Slot *slot;
    pthread_t *thread;
    int started;                   /* threads running */
    pthread_mutex_t mu;
    pthread_cond_t work, freed;    /* a slot was queued / a slot became free */
    int stop;
    long next_seq;
    int failed;
    ElbowError first;              /* the first failure */
};

static void *writer_main(void *arg) {
    FrameWriter *fw = arg;
    pthread_mutex_lock(&fw->mu);
    for (;;) {
        Slot *job = NULL;
        for (int k = 0; k < fw->nslots; k++) /* the oldest queued frame */
            if (fw->slot[k].state == 1 && (!job || fw->slot[k].seq < job->seq)) job = &fw->slot[k];
        if (!job) {
            if (fw->stop) break;
            pthread_cond_wait(&fw->work, &fw->mu);
            continue;
        }
        job->state = 2;
        int skip = fw->failed;
        pthread_mutex_unlock(&fw->mu);
        ElbowError e = {0, ""};
        int rc = skip ? 0 : frame_png_write(job->rgba, fw->w, fw->h, job->path, &e);
        pthread_mutex_lock(&fw->mu);
        if (rc && !fw->failed) {
            fw->failed = 1;
            fw->first = e;
        }
        job->state = 0;
        pthread_cond_broadcast(&fw->freed);
    }
    pthread_mutex_unlock(&fw->mu);
    return NULL;
}

FrameWriter *frame_writer_create(int w, int h, int threads, int slots, ElbowError *err) {
    if (threads < 1) threads = 1;
    if (slots < threads) slots = threads;
    FrameWriter *fw = calloc(1, sizeof *fw);
    if (!fw) {
        elbow_fail(err, ELBOW_EXIT_INTERNAL, "out of memory");
        return NULL;
    }
    fw->w = w;
    fw->h = h;
    fw->nthreads = threads;
    fw->nslots = slots;
    fw->slot = calloc((size_t)slots, sizeof *fw->slot);
    fw->thread = calloc((size_t)threads, sizeof *fw->thread);
    int ok = fw->slot && fw->thread;
    for (int k = 0; ok && k < slots; k++) ok = (fw->slot[k].rgba = malloc((size_t)w * (size_t)h * 4)) != NULL;
    pthread_mutex_init(&fw->mu, NULL);
    pthread_cond_init(&fw->work, NULL);
    pthread_cond_init(&fw->freed, NULL);
    for (int k = 0; ok && k < threads; k++) {
        ok = pthread_create(&fw->thread[k], NULL, writer_main, fw) == 0;
        if (ok) fw->started++;
    }
    if (!ok) {
        frame_writer_destroy(fw);
        elbow_fail(err, ELBOW_EXIT_INTERNAL, "frames: cannot start the PNG writer threads (out of memory)");
        return NULL;
    }
    return fw;
}

int frame_writer_submit(FrameWriter *fw, const unsigned char *rgba, const char *path) {
    pthread_mutex_lock(&fw->mu);
    Slot *free_slot = NULL;
    while (!fw->failed) {
        for (int k = 0; k < fw->nslots && !free_slot; k++)
            if (fw->slot[k].state == 0) free_slot = &fw->slot[k];
        if (free_slot) break;
        pthread_cond_wait(&fw->freed, &fw->mu);
    }
    if (fw->failed) {
        pthread_mutex_unlock(&fw->mu);
        return -1;
    }
    free_slot->state = 3; /* being filled: no thread takes it before the copy */
    pthread_mutex_unlock(&fw->mu);
    memcpy(free_slot->rgba, rgba, (size_t)fw->w * (size_t)fw->h * 4);
    snprintf(free_slot->path, sizeof free_slot->path, "%s", path);
    pthread_mutex_lock(&fw->mu);
    free_slot->seq = fw->next_seq++;
    free_slot->state = 1; /* queued */
    pthread_cond_signal(&fw->work);
    pthread_mutex_unlock(&fw->mu);
    return 0;
}

int frame_writer_finish(FrameWriter *fw, ElbowError *err) {
    pthread_mutex_lock(&fw->mu);
    for (;;) {
        int busy = 0;
        for (int k = 0; k < fw->nslots; k++) busy |= fw->slot[k].state != 0;
        if (!busy) break;
        pthread_cond_wait(&fw->freed, &fw->mu);
    }
    int failed = fw->failed;
    ElbowError first = fw->first;
    pthread_mutex_unlock(&fw->mu);
    if (!failed) return 0;
    if (!err) return first.code ? first.code : ELBOW_EXIT_OUTPUT;
    return elbow_fail(err, first.code ? first.code : ELBOW_EXIT_OUTPUT, "%s", first.msg);
}

void frame_writer_destroy(FrameWriter *fw) {
    if (!fw) return;
    if (fw->slot && fw->started) frame_writer_finish(fw, NULL);
    pthread_mutex_lock(&fw->mu);
    fw->stop = 1;
    pthread_cond_broadcast(&fw->work);
    pthread_mutex_unlock(&fw->mu);
    for (int k = 0; k < fw->started; k++) pthread_join(fw->thread[k], NULL);
    pthread_cond_destroy(&fw->work);
    pthread_cond_destroy(&fw->freed);
    pthread_mutex_destroy(&fw->mu);
    for (int k = 0; fw->slot && k < fw->nslots; k++) free(fw->slot[k].rgba);
    free(fw->slot);
    free(fw->thread);
    free(fw);
}
