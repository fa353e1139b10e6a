#include "io/movie.h"

#include <errno.h>
#include <pthread.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/dict.h>
#include <libavutil/error.h>
#include <libavutil/frame.h>
#include <libavutil/log.h>
#include <libavutil/opt.h>
#include <libavutil/pixfmt.h>
#include <libswscale/swscale.h>

/* The encoding runs on a worker thread of the movie's own, so the caller
 * (simulating and rendering) and the encoder overlap: anet_movie_frame
 * copies the frame into a free slot of a ring of ANET_MOVIE_SLOTS frame
 * buffers (waiting while all are full) and returns; the worker takes the
 * slots in order, converts (libswscale) and encodes (libx264) each, and
 * muxes the packets. The FFmpeg state (fmt, enc, st, frame, pkt, sws,
 * next_pts) belongs to the worker while it runs and to the caller before
 * it starts and after it is joined, so it needs no lock; the ring's
 * counters and the flags are under `lock`. A failure in the worker is
 * recorded in `werr` (written before `failed` is set under the lock, read
 * after it is seen under the lock) and the worker ends; the next
 * anet_movie_frame or anet_movie_close reports it. The calls into FFmpeg
 * are those of a sequential encoder, in the same order, so the file is
 * the same byte for byte.
 *
 * FFmpeg and x264 (which libavcodec routes through av_log) report through
 * one process-wide log callback. Library code never prints, so the first
 * anet_movie_open installs a callback that drops every message (once,
 * through pthread_once); failures are reported through the return codes,
 * which become anet_error texts. A program that wants FFmpeg's messages
 * can install its own callback after the first open. One message escapes:
 * libx264 reports a preset it does not know ("x264 [error]: invalid preset
 * 'NAME'") on stderr itself, before its log is routed through av_log; the
 * names are libx264's to judge (open_encoder), and the scene passes only
 * names of its list. */

#define MOVIE_MAX_SIDE    16384
#define MOVIE_MAX_THREADS 128
#define MOVIE_PATH_SIZE   1100 /* bytes of a path, with its terminating NUL */

struct anet_movie {
    /* the encoder: the worker's while it runs */
    AVFormatContext *fmt; /* muxer; fmt->pb is the temporary while open */
    AVCodecContext *enc;
    AVStream *st;
    AVFrame *frame; /* yuv420p, encoded size */
    AVPacket *pkt;
    struct SwsContext *sws;
    int64_t next_pts;
    anet_error werr; /* the worker's failure */
    /* fixed at open */
    int src_width;     /* width of the RGBA frames given (rows are 4*src_width bytes) */
    int width, height; /* encoded (even) */
    size_t slot_bytes; /* the first `height` rows of a frame: 4 * src_width * height */
    int created;       /* the temporary exists */
    char path[MOVIE_PATH_SIZE];
    char tmp[MOVIE_PATH_SIZE + 100];
    /* the ring: slot[(head + k) % ANET_MOVIE_SLOTS], k < count, hold the
     * frames not yet encoded, in order; slot[head] is the one the worker
     * is converting and encoding. The others are the caller's to fill. */
    unsigned char *slot[ANET_MOVIE_SLOTS];
    int head, count;
    int closing;  /* no more frames: the worker empties the ring and ends */
    int stopping; /* aborted: the worker ends after the frame at hand */
    int failed;   /* the worker failed (werr says why) and ended */
    pthread_mutex_t lock;
    pthread_cond_t filled;  /* count went up, or closing or stopping was set */
    pthread_cond_t drained; /* count went down, or failed was set */
    int sync;               /* how many of lock, filled, drained are initialised */
    pthread_t worker;
    int running; /* worker started and not joined */
};

static void *worker_main(void *arg);

static void drop_log(void *avcl, int level, const char *fmt, va_list ap)
{
    (void)avcl;
    (void)level;
    (void)fmt;
    (void)ap;
}

static pthread_once_t quiet_once = PTHREAD_ONCE_INIT;

static void install_quiet_log(void)
{
    av_log_set_callback(drop_log);
}

/* FFmpeg's text for an AVERROR code. */
static const char *av_text(int code, char *buf, size_t size)
{
    if (av_strerror(code, buf, size) < 0)
        snprintf(buf, size, "error %d", code);
    return buf;
}

/* desc's numbers in their ranges. The preset is libx264's to judge, when
 * the encoder opens (open_encoder). */
static int check_desc(const char *path, const anet_movie_desc *d, anet_error *err)
{
    if (d->width < 2 || d->height < 2 || d->width > MOVIE_MAX_SIDE || d->height > MOVIE_MAX_SIDE)
        return anet_error_set(err, ANET_EINPUT, "%s: movie size %dx%d out of range (2..%d)", path,
                              d->width, d->height, MOVIE_MAX_SIDE);
    if (d->fps < 1 || d->fps > 240)
        return anet_error_set(err, ANET_EINPUT, "%s: movie fps %d out of range (1..240)", path,
                              d->fps);
    if (d->crf > 51)
        return anet_error_set(err, ANET_EINPUT, "%s: movie crf %d out of range (0..51)", path,
                              d->crf);
    if (d->threads < 0 || d->threads > MOVIE_MAX_THREADS)
        return anet_error_set(err, ANET_EINPUT, "%s: movie threads %d out of range (0..%d)", path,
                              d->threads, MOVIE_MAX_THREADS);
    return ANET_OK;
}

/* Sets err to "PATH: WHAT: FFmpeg's text for rc" and returns its status:
 * ANET_ENOMEM when rc is AVERROR(ENOMEM), else ANET_EIO. */
static int av_fail(anet_error *err, const char *path, const char *what, int rc)
{
    char avmsg[256];
    return anet_error_set(err, rc == AVERROR(ENOMEM) ? ANET_ENOMEM : ANET_EIO, "%s: %s: %s", path,
                          what, av_text(rc, avmsg, sizeof avmsg));
}

/* Asks the worker to end (`flag` is m->closing or m->stopping) and joins it. */
static void join_worker(anet_movie *m, int *flag)
{
    if (!m->running)
        return;
    pthread_mutex_lock(&m->lock);
    *flag = 1;
    pthread_cond_signal(&m->filled);
    pthread_mutex_unlock(&m->lock);
    pthread_join(m->worker, NULL);
    m->running = 0;
}

/* ---- the steps of anet_movie_open, each with its undoing --------------
 *
 * Each open_* step either makes all it is for, or fails with err set and
 * leaves m as it found it (through its close_*). Each close_* frees what
 * its step holds, also when only part of it was made, and is a no-op when
 * nothing is. */

/* Frees the ring's buffers and destroys the lock and conditions made. */
static void close_ring(anet_movie *m)
{
    for (int k = 0; k < ANET_MOVIE_SLOTS; k++) {
        free(m->slot[k]);
        m->slot[k] = NULL;
    }
    if (m->sync > 2)
        pthread_cond_destroy(&m->drained);
    if (m->sync > 1)
        pthread_cond_destroy(&m->filled);
    if (m->sync > 0)
        pthread_mutex_destroy(&m->lock);
    m->sync = 0;
}

/* The ring of frames waiting for the worker: its lock and conditions
 * (m->sync = 3) and ANET_MOVIE_SLOTS buffers of m->slot_bytes. */
static int open_ring(anet_movie *m, anet_error *err)
{
    int rc;
    if ((rc = pthread_mutex_init(&m->lock, NULL)) != 0)
        goto fail;
    m->sync = 1;
    if ((rc = pthread_cond_init(&m->filled, NULL)) != 0)
        goto fail;
    m->sync = 2;
    if ((rc = pthread_cond_init(&m->drained, NULL)) != 0)
        goto fail;
    m->sync = 3;
    rc = ENOMEM;
    for (int k = 0; k < ANET_MOVIE_SLOTS; k++)
        if ((m->slot[k] = malloc(m->slot_bytes)) == NULL)
            goto fail;
    return ANET_OK;

fail:
    close_ring(m);
    return av_fail(err, m->path, "cannot set up the frame queue", AVERROR(rc));
}

static void close_conversion(anet_movie *m)
{
    av_frame_free(&m->frame);
    sws_freeContext(m->sws);
    m->sws = NULL;
}

/* The frame the worker converts into (yuv420p, m->width x m->height, its
 * buffers allocated) and the RGBA -> yuv420p conversion, BT.709 limited
 * range as the encoder tags the stream: m->frame and m->sws. */
static int open_conversion(anet_movie *m, anet_error *err)
{
    const char *what = "cannot allocate a frame";
    int rc = AVERROR(ENOMEM);
    if ((m->frame = av_frame_alloc()) == NULL)
        goto fail;
    m->frame->format = AV_PIX_FMT_YUV420P;
    m->frame->width = m->width;
    m->frame->height = m->height;
    if ((rc = av_frame_get_buffer(m->frame, 0)) < 0)
        goto fail;
    what = "cannot set up the colour conversion";
    rc = AVERROR(ENOMEM);
    m->sws = sws_getContext(m->width, m->height, AV_PIX_FMT_RGBA, m->width, m->height,
                            AV_PIX_FMT_YUV420P, SWS_BILINEAR | SWS_ACCURATE_RND, NULL, NULL, NULL);
    if (m->sws == NULL)
        goto fail;
    const int *bt709 = sws_getCoefficients(SWS_CS_ITU709);
    if ((rc = sws_setColorspaceDetails(m->sws, bt709, 1, bt709, 0, 0, 1 << 16, 1 << 16)) < 0)
        goto fail;
    return ANET_OK;

fail:
    close_conversion(m);
    return av_fail(err, m->path, what, rc);
}

/* An encoder context of codec for width x height yuv420p (BT.709, limited
 * range, square pixels) at desc's fps and threads, frame i stamped i in
 * time base 1/fps, a key frame every 2 s; out-of-band headers when
 * global_header. Not opened, no private options set; NULL when out of
 * memory. */
static AVCodecContext *encoder_context(const AVCodec *codec, int width, int height,
                                       const anet_movie_desc *desc, int global_header)
{
    AVCodecContext *enc = avcodec_alloc_context3(codec);
    if (enc == NULL)
        return NULL;
    enc->width = width;
    enc->height = height;
    enc->pix_fmt = AV_PIX_FMT_YUV420P;
    enc->time_base = (AVRational){1, desc->fps};
    enc->framerate = (AVRational){desc->fps, 1};
    enc->sample_aspect_ratio = (AVRational){1, 1};
    enc->gop_size = 2 * desc->fps;
    enc->thread_count = desc->threads;
    enc->color_range = AVCOL_RANGE_MPEG;
    enc->colorspace = AVCOL_SPC_BT709;
    enc->color_primaries = AVCOL_PRI_BT709;
    enc->color_trc = AVCOL_TRC_BT709;
    if (global_header)
        enc->flags |= AV_CODEC_FLAG_GLOBAL_HEADER;
    return enc;
}

/* x264's rate factor for desc (its crf, or ANET_MOVIE_DEFAULT_CRF). */
static double crf_of(const anet_movie_desc *desc)
{
    return desc->crf < 0 ? ANET_MOVIE_DEFAULT_CRF : desc->crf;
}

/* Whether desc's preset is why an encoder of desc failed to open: one of
 * the same settings but libx264's default preset opens. (libx264 checks
 * the name only as the encoder opens, failing with a bare
 * AVERROR(EINVAL).) */
static int preset_to_blame(const AVCodec *codec, int width, int height, const anet_movie_desc *desc,
                           int global_header)
{
    AVCodecContext *enc = encoder_context(codec, width, height, desc, global_header);
    int opens = enc != NULL && av_opt_set_double(enc->priv_data, "crf", crf_of(desc), 0) >= 0 &&
                avcodec_open2(enc, codec, NULL) >= 0;
    avcodec_free_context(&enc);
    return opens;
}

static void close_encoder(anet_movie *m)
{
    avcodec_free_context(&m->enc);
    av_packet_free(&m->pkt);
}

/* The H.264 encoder of m->width x m->height (encoder_context) at desc's
 * crf and preset, opened, and the packet it fills: m->enc and m->pkt. A
 * preset libx264 does not know is ANET_EINPUT "PATH: unknown x264 preset
 * 'NAME'"; libx264 is the authority on the names. */
static int open_encoder(anet_movie *m, const AVCodec *codec, const anet_movie_desc *desc,
                        int global_header, anet_error *err)
{
    const char *what = "cannot set up the x264 encoder";
    int rc = AVERROR(ENOMEM), opening = 0;
    m->enc = encoder_context(codec, m->width, m->height, desc, global_header);
    if (m->enc == NULL || (m->pkt = av_packet_alloc()) == NULL)
        goto fail;
    what = "cannot set the x264 options";
    if ((rc = av_opt_set(m->enc->priv_data, "preset",
                         desc->preset ? desc->preset : ANET_MOVIE_DEFAULT_PRESET, 0)) < 0 ||
        (rc = av_opt_set_double(m->enc->priv_data, "crf", crf_of(desc), 0)) < 0)
        goto fail;
    what = "cannot open the x264 encoder";
    opening = 1;
    if ((rc = avcodec_open2(m->enc, codec, NULL)) < 0)
        goto fail;
    return ANET_OK;

fail:
    close_encoder(m);
    if (opening && rc == AVERROR(EINVAL) && desc->preset != NULL &&
        preset_to_blame(codec, m->width, m->height, desc, global_header))
        return anet_error_set(err, ANET_EINPUT, "%s: unknown x264 preset '%.80s'", m->path,
                              desc->preset);
    return av_fail(err, m->path, what, rc);
}

/* Closes the temporary (removing it if it was created) and frees the
 * muxer. */
static void close_muxer(anet_movie *m)
{
    if (m->fmt != NULL) {
        if (m->fmt->pb != NULL)
            avio_closep(&m->fmt->pb);
        avformat_free_context(m->fmt);
        m->fmt = NULL;
        m->st = NULL;
    }
    if (m->created)
        remove(m->tmp);
    m->created = 0;
}

/* The mp4 muxer (format mp4: the temporary's name has no .mp4 ending)
 * with one video stream of the opened encoder m->enc, writing into the
 * temporary m->tmp, created (m->created), its header written; faststart
 * rewrites the file at the trailer so the index (moov) precedes the
 * frames (mdat). m->fmt and m->st. */
static int open_muxer(anet_movie *m, const AVOutputFormat *mp4, anet_error *err)
{
    char avmsg[256];
    AVDictionary *opts = NULL;
    const char *what = "cannot set up the mp4 muxer";
    int rc;
    if ((rc = avformat_alloc_output_context2(&m->fmt, mp4, NULL, m->tmp)) < 0)
        goto fail;
    rc = AVERROR(ENOMEM);
    if ((m->st = avformat_new_stream(m->fmt, NULL)) == NULL)
        goto fail;
    what = "cannot set up the video stream";
    if ((rc = avcodec_parameters_from_context(m->st->codecpar, m->enc)) < 0)
        goto fail;
    /* the mp4 muxer scales this up to a multiple of fps of at least 10000
     * per second; every timestamp stays an exact multiple of 1/fps */
    m->st->time_base = m->enc->time_base;
    m->st->avg_frame_rate = m->enc->framerate;
    if ((rc = avio_open(&m->fmt->pb, m->tmp, AVIO_FLAG_WRITE)) < 0) {
        anet_error_set(err, ANET_EIO, "%s: cannot create: %s", m->path,
                       av_text(rc, avmsg, sizeof avmsg));
        what = NULL;
        goto fail;
    }
    m->created = 1;
    what = "cannot write the mp4 header";
    if ((rc = av_dict_set(&opts, "movflags", "+faststart", 0)) < 0)
        goto fail;
    if ((rc = avformat_write_header(m->fmt, &opts)) < 0)
        goto fail;
    if (av_dict_count(opts) != 0) {
        what = "the mp4 muxer does not know movflags=+faststart";
        rc = AVERROR(EINVAL);
        goto fail;
    }
    av_dict_free(&opts);
    return ANET_OK;

fail:
    av_dict_free(&opts);
    close_muxer(m);
    return what != NULL ? av_fail(err, m->path, what, rc) : ANET_EIO;
}

/* The worker, last: from here on the encoder is its own (m->running). */
static int start_worker(anet_movie *m, anet_error *err)
{
    int rc = pthread_create(&m->worker, NULL, worker_main, m);
    if (rc != 0)
        return av_fail(err, m->path, "cannot start the encoding thread", AVERROR(rc));
    m->running = 1;
    return ANET_OK;
}

/* Frees everything m holds (stopping the worker first); removes the
 * temporary if it was created. */
static void movie_free(anet_movie *m)
{
    if (m == NULL)
        return;
    join_worker(m, &m->stopping);
    close_muxer(m);
    close_encoder(m);
    close_conversion(m);
    close_ring(m);
    free(m);
}

/* A movie of nothing yet but its names (path, and the temporary
 * "PATH.tmp-PID") and sizes: desc's, encoded rounded down to even. */
static anet_movie *movie_alloc(const char *path, const anet_movie_desc *desc, anet_error *err)
{
    anet_movie *m = calloc(1, sizeof *m);
    if (m == NULL) {
        anet_error_set(err, ANET_ENOMEM, "%s: out of memory", path);
        return NULL;
    }
    snprintf(m->path, sizeof m->path, "%s", path);
    snprintf(m->tmp, sizeof m->tmp, "%s.tmp-%ld", path, (long)getpid());
    anet_error_reset(&m->werr);
    m->src_width = desc->width;
    m->width = desc->width & ~1;
    m->height = desc->height & ~1;
    m->slot_bytes = (size_t)4 * desc->width * m->height;
    return m;
}

anet_movie *anet_movie_open(const char *path, const anet_movie_desc *desc, anet_error *err)
{
    pthread_once(&quiet_once, install_quiet_log);
    if (strlen(path) >= MOVIE_PATH_SIZE) {
        anet_error_set(err, ANET_EINPUT, "%.60s...: path too long (at most %d bytes)", path,
                       MOVIE_PATH_SIZE - 1);
        return NULL;
    }
    if (check_desc(path, desc, err) != ANET_OK)
        return NULL;
    const AVCodec *codec = avcodec_find_encoder_by_name("libx264");
    if (codec == NULL) {
        anet_error_set(err, ANET_EIO,
                       "%s: this libavcodec has no H.264 encoder libx264 (build FFmpeg with "
                       "--enable-libx264)",
                       path);
        return NULL;
    }
    const AVOutputFormat *mp4 = av_guess_format("mp4", NULL, NULL);
    if (mp4 == NULL) {
        av_fail(err, path, "cannot set up the mp4 muxer", AVERROR(EINVAL));
        return NULL;
    }
    int global_header = (mp4->flags & AVFMT_GLOBALHEADER) != 0;

    anet_movie *m = movie_alloc(path, desc, err);
    if (m == NULL)
        return NULL;
    if (open_ring(m, err) != ANET_OK || open_conversion(m, err) != ANET_OK ||
        open_encoder(m, codec, desc, global_header, err) != ANET_OK ||
        open_muxer(m, mp4, err) != ANET_OK || start_worker(m, err) != ANET_OK) {
        movie_free(m); /* removes the temporary if it was created */
        return NULL;
    }
    return m;
}

void anet_movie_size(const anet_movie *m, int *width, int *height)
{
    if (width != NULL)
        *width = m->width;
    if (height != NULL)
        *height = m->height;
}

/* Sends frame (NULL: flush) to the encoder and muxes every packet it has
 * ready. 0 or an AVERROR code. */
static int encode(anet_movie *m, const AVFrame *frame)
{
    int rc = avcodec_send_frame(m->enc, frame);
    while (rc >= 0) {
        rc = avcodec_receive_packet(m->enc, m->pkt);
        if (rc == AVERROR(EAGAIN) || rc == AVERROR_EOF)
            return 0;
        if (rc < 0)
            break;
        /* every frame lasts 1/fps; without it the last frame gets no
         * duration and the movie would be one frame short */
        m->pkt->duration = 1;
        av_packet_rescale_ts(m->pkt, m->enc->time_base, m->st->time_base);
        m->pkt->stream_index = m->st->index;
        rc = av_interleaved_write_frame(m->fmt, m->pkt); /* unreferences pkt */
    }
    return rc;
}

/* Converts and encodes one frame (the worker's side of anet_movie_frame).
 * ANET_OK, or ANET_EIO with m->werr set. */
static int encode_rgba(anet_movie *m, const unsigned char *rgba)
{
    char avmsg[256];
    int64_t index = m->next_pts;
    int rc = av_frame_make_writable(m->frame);
    if (rc >= 0) {
        /* the top-left even-sized region: the first m->height rows, each
         * read from the full width of the frame given */
        const uint8_t *src[4] = {rgba, NULL, NULL, NULL};
        const int stride[4] = {4 * m->src_width, 0, 0, 0};
        rc = sws_scale(m->sws, src, stride, 0, m->height, m->frame->data, m->frame->linesize);
    }
    if (rc >= 0) {
        m->frame->pts = index;
        rc = encode(m, m->frame);
    }
    if (rc < 0)
        return anet_error_set(&m->werr, ANET_EIO, "%s: cannot encode frame %lld: %s", m->path,
                              (long long)index, av_text(rc, avmsg, sizeof avmsg));
    m->next_pts++;
    return ANET_OK;
}

/* The worker: encodes the ring's frames in order until closing (and the
 * ring is empty), stopping, or a failure. */
static void *worker_main(void *arg)
{
    anet_movie *m = arg;
    pthread_mutex_lock(&m->lock);
    for (;;) {
        while (m->count == 0 && !m->closing && !m->stopping)
            pthread_cond_wait(&m->filled, &m->lock);
        if (m->stopping || m->count == 0)
            break;
        const unsigned char *rgba = m->slot[m->head];
        pthread_mutex_unlock(&m->lock);
        int rc = encode_rgba(m, rgba);
        pthread_mutex_lock(&m->lock);
        m->head = (m->head + 1) % ANET_MOVIE_SLOTS;
        m->count--;
        if (rc != ANET_OK)
            m->failed = 1;
        pthread_cond_signal(&m->drained);
        if (rc != ANET_OK)
            break;
    }
    pthread_mutex_unlock(&m->lock);
    return NULL;
}

int anet_movie_frame(anet_movie *m, const unsigned char *rgba, anet_error *err)
{
    /* a free slot: the one after the frames waiting */
    pthread_mutex_lock(&m->lock);
    while (m->count == ANET_MOVIE_SLOTS && !m->failed)
        pthread_cond_wait(&m->drained, &m->lock);
    int failed = m->failed;
    int tail = (m->head + m->count) % ANET_MOVIE_SLOTS;
    pthread_mutex_unlock(&m->lock);
    if (failed)
        return anet_error_set(err, ANET_EIO, "%s", m->werr.text);
    /* outside the lock: the worker does not touch this slot until count
     * covers it; only the rows encoded are copied */
    memcpy(m->slot[tail], rgba, m->slot_bytes);
    pthread_mutex_lock(&m->lock);
    m->count++;
    pthread_cond_signal(&m->filled);
    pthread_mutex_unlock(&m->lock);
    return ANET_OK;
}

int anet_movie_close(anet_movie *m, anet_error *err)
{
    char avmsg[256];
    const char *what = NULL; /* the step that failed with AVERROR code rc */
    int rc = 0;
    /* the worker encodes what the ring holds and ends; the encoder is the
     * caller's again */
    join_worker(m, &m->closing);
    if (m->failed) {
        anet_error_set(err, ANET_EIO, "%s", m->werr.text);
        goto fail;
    }
    what = "cannot flush the encoder";
    if ((rc = encode(m, NULL)) < 0)
        goto fail;
    what = "cannot write the mp4 index";
    if ((rc = av_write_trailer(m->fmt)) < 0)
        goto fail;
    what = "cannot write";
    if ((rc = avio_closep(&m->fmt->pb)) < 0)
        goto fail;
    if (rename(m->tmp, m->path) != 0) {
        anet_error_set(err, ANET_EIO, "%s: cannot rename into place: %s", m->path, strerror(errno));
        what = NULL;
        goto fail;
    }
    m->created = 0;
    movie_free(m);
    return ANET_OK;

fail:
    if (what != NULL)
        anet_error_set(err, ANET_EIO, "%s: %s: %s", m->path, what,
                       av_text(rc, avmsg, sizeof avmsg));
    movie_free(m); /* closes and removes the temporary */
    return ANET_EIO;
}

void anet_movie_abort(anet_movie *m)
{
    movie_free(m);
}

/* ---- joining parts without re-encoding --------------------------------- */

typedef struct {
    AVFormatContext *in, *out;
    AVStream *ost;
    AVPacket *pkt;
    const char *path;
    char tmp[MOVIE_PATH_SIZE + 100];
    int created;
} join_state;

static void join_close(join_state *j)
{
    if (j->in != NULL)
        avformat_close_input(&j->in);
    if (j->out != NULL) {
        if (j->out->pb != NULL)
            avio_closep(&j->out->pb);
        avformat_free_context(j->out);
        j->out = NULL;
    }
    if (j->created)
        remove(j->tmp);
    j->created = 0;
    av_packet_free(&j->pkt);
}

/* Opens part `name` as j->in; its one video stream into *st. */
static int join_open_part(join_state *j, const char *name, AVStream **st, anet_error *err)
{
    int rc = avformat_open_input(&j->in, name, NULL, NULL);
    if (rc < 0)
        return av_fail(err, name, "cannot open the movie part", rc);
    if ((rc = avformat_find_stream_info(j->in, NULL)) < 0)
        return av_fail(err, name, "cannot read the movie part", rc);
    if (j->in->nb_streams != 1 || j->in->streams[0]->codecpar->codec_type != AVMEDIA_TYPE_VIDEO)
        return anet_error_set(err, ANET_EINPUT, "%s: not a movie part (one video stream)", name);
    *st = j->in->streams[0];
    return ANET_OK;
}

/* The output, its stream a copy of the first part's: j->out, j->ost. */
static int join_open_output(join_state *j, const AVStream *ist, anet_error *err)
{
    AVDictionary *opts = NULL;
    const AVOutputFormat *mp4 = av_guess_format("mp4", NULL, NULL);
    int rc = avformat_alloc_output_context2(&j->out, mp4, NULL, j->tmp);
    if (rc < 0)
        return av_fail(err, j->path, "cannot set up the mp4 muxer", rc);
    if ((j->ost = avformat_new_stream(j->out, NULL)) == NULL)
        return av_fail(err, j->path, "cannot set up the video stream", AVERROR(ENOMEM));
    if ((rc = avcodec_parameters_copy(j->ost->codecpar, ist->codecpar)) < 0)
        return av_fail(err, j->path, "cannot set up the video stream", rc);
    j->ost->codecpar->codec_tag = 0;
    j->ost->time_base = ist->time_base;
    j->ost->avg_frame_rate = ist->avg_frame_rate;
    if ((rc = avio_open(&j->out->pb, j->tmp, AVIO_FLAG_WRITE)) < 0)
        return av_fail(err, j->path, "cannot create", rc);
    j->created = 1;
    if ((rc = av_dict_set(&opts, "movflags", "+faststart", 0)) >= 0)
        rc = avformat_write_header(j->out, &opts);
    av_dict_free(&opts);
    return rc < 0 ? av_fail(err, j->path, "cannot write the mp4 header", rc) : ANET_OK;
}

/* The decoding delay of part `name`: how far its first packet's decoding
 * time precedes its presentation (x264 with B-frames: 2 frames, but none
 * in a part too short to hold B-frames), in time base tb. */
static int join_delay(join_state *j, const char *name, AVRational tb, int64_t *delay,
                      anet_error *err)
{
    AVStream *ist = NULL;
    int rc = join_open_part(j, name, &ist, err);
    if (rc == ANET_OK) {
        int a = av_read_frame(j->in, j->pkt);
        *delay = 0;
        if (a >= 0 && j->pkt->pts != AV_NOPTS_VALUE && j->pkt->dts != AV_NOPTS_VALUE)
            *delay = av_rescale_q(j->pkt->pts - j->pkt->dts, ist->time_base, tb);
        else if (a < 0 && a != AVERROR_EOF)
            rc = av_fail(err, name, "cannot read the movie part", a);
        av_packet_unref(j->pkt);
    }
    avformat_close_input(&j->in);
    return rc;
}

/* Copies the packets of the open part into the output, stamped from
 * *offset on (output time base), its decoding times `lag` earlier (so
 * that every part has the largest decoding delay of them all and the
 * decoding times rise across the joins); *offset moves past the part's
 * end. */
static int join_copy(join_state *j, const AVStream *ist, const char *name, int64_t lag,
                     int64_t *offset, anet_error *err)
{
    int64_t end = *offset;
    int rc;
    while ((rc = av_read_frame(j->in, j->pkt)) >= 0) {
        av_packet_rescale_ts(j->pkt, ist->time_base, j->ost->time_base);
        if (j->pkt->pts != AV_NOPTS_VALUE)
            j->pkt->pts += *offset;
        if (j->pkt->dts != AV_NOPTS_VALUE)
            j->pkt->dts += *offset - lag;
        if (j->pkt->pts != AV_NOPTS_VALUE && j->pkt->pts + j->pkt->duration > end)
            end = j->pkt->pts + j->pkt->duration;
        j->pkt->stream_index = j->ost->index;
        j->pkt->pos = -1;
        if ((rc = av_interleaved_write_frame(j->out, j->pkt)) < 0)
            return av_fail(err, j->path, "cannot write the joined movie", rc);
    }
    if (rc != AVERROR_EOF)
        return av_fail(err, name, "cannot read the movie part", rc);
    *offset = end;
    return ANET_OK;
}

int anet_movie_join(const char *path, const char *const *parts, int n, anet_error *err)
{
    pthread_once(&quiet_once, install_quiet_log);
    join_state j = {.path = path};
    if (strlen(path) >= MOVIE_PATH_SIZE)
        return anet_error_set(err, ANET_EINPUT, "%.60s...: path too long", path);
    snprintf(j.tmp, sizeof j.tmp, "%s.tmp-%ld", path, (long)getpid());
    int rc = ANET_OK;
    int64_t offset = 0, most = 0;
    int64_t *delay = malloc((size_t)(n > 0 ? n : 1) * sizeof *delay);
    if ((j.pkt = av_packet_alloc()) == NULL || delay == NULL)
        rc = anet_error_set(err, ANET_ENOMEM, "%s: out of memory", path);
    /* the parts' decoding delays, in a time base fine enough for all */
    const AVRational tb = {1, 1 << 20};
    for (int k = 0; k < n && rc == ANET_OK; k++)
        if ((rc = join_delay(&j, parts[k], tb, &delay[k], err)) == ANET_OK && delay[k] > most)
            most = delay[k];
    for (int k = 0; k < n && rc == ANET_OK; k++) {
        AVStream *ist = NULL;
        if ((rc = join_open_part(&j, parts[k], &ist, err)) != ANET_OK)
            break;
        if (k == 0)
            rc = join_open_output(&j, ist, err);
        else if (ist->codecpar->extradata_size != j.ost->codecpar->extradata_size ||
                 ist->codecpar->width != j.ost->codecpar->width ||
                 ist->codecpar->height != j.ost->codecpar->height ||
                 memcmp(ist->codecpar->extradata, j.ost->codecpar->extradata,
                        (size_t)ist->codecpar->extradata_size) != 0)
            rc = anet_error_set(err, ANET_EINPUT,
                                "%s: encoded with other settings than %s: the parts cannot be "
                                "joined",
                                parts[k], parts[0]);
        if (rc == ANET_OK)
            rc = join_copy(&j, ist, parts[k], av_rescale_q(most - delay[k], tb, j.ost->time_base),
                           &offset, err);
        avformat_close_input(&j.in);
    }
    if (rc == ANET_OK && n > 0) {
        int a = av_write_trailer(j.out);
        if (a >= 0)
            a = avio_closep(&j.out->pb);
        if (a < 0)
            rc = av_fail(err, path, "cannot write the mp4 index", a);
        else if (rename(j.tmp, path) != 0)
            rc = anet_error_set(err, ANET_EIO, "%s: cannot rename into place: %s", path,
                                strerror(errno));
        else
            j.created = 0;
    }
    join_close(&j);
    free(delay);
    return rc;
}
