/* MP4 movies: files decoded back with libavformat/libavcodec (codec, pixel
 * format, size, frame count, duration, timestamps, the first frame's
 * pixels, the order of the frames), faststart, odd sizes, bad settings,
 * the presets as libx264 judges them,
 * failures and aborts that leave no file, the same bytes however the
 * encoding thread keeps up, a failure inside the encoding thread, and the
 * encoding speed at 720p (printed, not asserted). */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <dirent.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <signal.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libavutil/frame.h>
#include <libavutil/pixfmt.h>
#include <libswscale/swscale.h>

#include "core/error.h"
#include "core/status.h"
#include "io/movie.h"
#include "testutil.h"

static char tmpdir[256];

static int setup(void **state)
{
    (void)state;
    return scratch_make(tmpdir, "test_movie");
}

static int teardown(void **state)
{
    (void)state;
    return scratch_remove(tmpdir);
}

/* tmpdir/name (static buffer, one of several in rotation). */
static const char *tmp_path(const char *name)
{
    return scratch_path(tmpdir, name);
}

static anet_movie_desc desc_of(int width, int height, int fps)
{
    anet_movie_desc d = {width, height, fps, -1, NULL, 0};
    return d;
}

/* Frame i of the small test movie: white, with a 12x12 square in a colour
 * of its own moving right and down by one pixel a frame; starts at (5, 7)
 * so its edges fall across 2x2 chroma blocks. */
static void square_frame(unsigned char *rgba, int width, int height, int i)
{
    memset(rgba, 255, (size_t)width * height * 4);
    for (int y = 7 + i / 2; y < 7 + i / 2 + 12 && y < height; y++)
        for (int x = 5 + i; x < 5 + i + 12 && x < width; x++) {
            unsigned char *p = rgba + ((size_t)y * width + x) * 4;
            p[0] = 40;
            p[1] = 90;
            p[2] = 220;
        }
}

/* What a movie file decodes to. */
typedef struct {
    enum AVCodecID codec;
    enum AVPixelFormat pix_fmt;
    enum AVColorSpace colorspace;
    enum AVColorRange color_range;
    AVRational time_base; /* of the video stream */
    int width, height;
    int n_frames;
    double duration;        /* of the container, seconds */
    double stream_duration; /* of the video stream, seconds */
    int pts_exact;          /* frame i is stamped exactly i/fps */
    unsigned char *first;   /* the first frame, RGBA, width*height*4 */
    int keep;               /* set before decoding: keep frames 0..keep-1 in `all` */
    unsigned char *all[64]; /* frame i (i < keep), RGBA, width*height*4 */
} decoded;

/* Frame f converted to RGBA (its own colour space and range). */
static unsigned char *frame_to_rgba(const AVFrame *f)
{
    unsigned char *rgba = malloc((size_t)f->width * f->height * 4);
    assert_non_null(rgba);
    struct SwsContext *sws =
        sws_getContext(f->width, f->height, f->format, f->width, f->height, AV_PIX_FMT_RGBA,
                       SWS_BILINEAR | SWS_ACCURATE_RND | SWS_FULL_CHR_H_INT, NULL, NULL, NULL);
    assert_non_null(sws);
    int cs = f->colorspace == AVCOL_SPC_BT709 ? SWS_CS_ITU709 : SWS_CS_ITU601;
    const int *coef = sws_getCoefficients(cs);
    assert_true(sws_setColorspaceDetails(sws, coef, f->color_range == AVCOL_RANGE_JPEG, coef, 1, 0,
                                         1 << 16, 1 << 16) >= 0);
    uint8_t *dst[4] = {rgba, NULL, NULL, NULL};
    int stride[4] = {4 * f->width, 0, 0, 0};
    assert_int_equal(
        sws_scale(sws, (const uint8_t *const *)f->data, f->linesize, 0, f->height, dst, stride),
        f->height);
    sws_freeContext(sws);
    return rgba;
}

/* rgba (width x height, even) converted to yuv420p as anet_movie does
 * (BT.709, limited range) and back to RGBA, without encoding. */
static unsigned char *through_yuv420p(const unsigned char *rgba, int width, int height)
{
    AVFrame *f = av_frame_alloc();
    assert_non_null(f);
    f->format = AV_PIX_FMT_YUV420P;
    f->width = width;
    f->height = height;
    f->colorspace = AVCOL_SPC_BT709;
    f->color_range = AVCOL_RANGE_MPEG;
    assert_int_equal(av_frame_get_buffer(f, 0), 0);
    struct SwsContext *sws =
        sws_getContext(width, height, AV_PIX_FMT_RGBA, width, height, AV_PIX_FMT_YUV420P,
                       SWS_BILINEAR | SWS_ACCURATE_RND, NULL, NULL, NULL);
    assert_non_null(sws);
    const int *coef = sws_getCoefficients(SWS_CS_ITU709);
    assert_true(sws_setColorspaceDetails(sws, coef, 1, coef, 0, 0, 1 << 16, 1 << 16) >= 0);
    const uint8_t *src[4] = {rgba, NULL, NULL, NULL};
    int stride[4] = {4 * width, 0, 0, 0};
    assert_int_equal(sws_scale(sws, src, stride, 0, height, f->data, f->linesize), height);
    sws_freeContext(sws);
    unsigned char *back = frame_to_rgba(f);
    av_frame_free(&f);
    return back;
}

/* Records frame f, the n-th decoded, of a stream with time base tb. */
static void take_frame(decoded *out, const AVFrame *f, AVRational tb, int fps)
{
    int64_t pts = f->best_effort_timestamp;
    /* pts * tb == n / fps, in integers */
    if (pts == AV_NOPTS_VALUE || pts * tb.num * fps != (int64_t)out->n_frames * tb.den)
        out->pts_exact = 0;
    if (out->n_frames == 0)
        out->first = frame_to_rgba(f);
    if (out->n_frames < out->keep)
        out->all[out->n_frames] = frame_to_rgba(f);
    out->n_frames++;
}

static void decode_file(const char *path, int fps, decoded *out)
{
    int keep = out->keep < 64 ? out->keep : 64;
    memset(out, 0, sizeof *out);
    out->keep = keep;
    out->pts_exact = 1;
    AVFormatContext *ic = NULL;
    assert_int_equal(avformat_open_input(&ic, path, NULL, NULL), 0);
    assert_true(avformat_find_stream_info(ic, NULL) >= 0);
    const AVCodec *dec = NULL;
    int si = av_find_best_stream(ic, AVMEDIA_TYPE_VIDEO, -1, -1, &dec, 0);
    assert_true(si >= 0);
    assert_non_null(dec);
    AVStream *st = ic->streams[si];
    out->codec = st->codecpar->codec_id;
    out->pix_fmt = st->codecpar->format;
    out->colorspace = st->codecpar->color_space;
    out->color_range = st->codecpar->color_range;
    out->time_base = st->time_base;
    out->width = st->codecpar->width;
    out->height = st->codecpar->height;
    out->duration = ic->duration == AV_NOPTS_VALUE ? -1 : ic->duration / (double)AV_TIME_BASE;
    out->stream_duration =
        st->duration == AV_NOPTS_VALUE ? -1 : st->duration * av_q2d(st->time_base);

    AVCodecContext *dc = avcodec_alloc_context3(dec);
    assert_non_null(dc);
    assert_true(avcodec_parameters_to_context(dc, st->codecpar) >= 0);
    dc->pkt_timebase = st->time_base;
    assert_int_equal(avcodec_open2(dc, dec, NULL), 0);
    AVPacket *pkt = av_packet_alloc();
    AVFrame *f = av_frame_alloc();
    assert_non_null(pkt);
    assert_non_null(f);
    int eof = 0;
    while (!eof) {
        int rc = av_read_frame(ic, pkt);
        if (rc == AVERROR_EOF) {
            eof = 1;
            rc = avcodec_send_packet(dc, NULL);
        } else {
            assert_int_equal(rc, 0);
            rc = pkt->stream_index == si ? avcodec_send_packet(dc, pkt) : 0;
            av_packet_unref(pkt);
        }
        assert_true(rc >= 0);
        while ((rc = avcodec_receive_frame(dc, f)) == 0) {
            take_frame(out, f, st->time_base, fps);
            av_frame_unref(f);
        }
        assert_true(rc == AVERROR(EAGAIN) || rc == AVERROR_EOF);
    }
    av_frame_free(&f);
    av_packet_free(&pkt);
    avcodec_free_context(&dc);
    avformat_close_input(&ic);
}

/* The order of the top-level boxes "moov" and "mdat": 1 if moov comes
 * first, 0 if mdat does; fails if either is missing. */
static int moov_before_mdat(const char *path)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    long moov = -1, mdat = -1, pos = 0;
    unsigned char h[16];
    while (fread(h, 1, 8, f) == 8) {
        uint64_t size = (uint64_t)h[0] << 24 | (uint64_t)h[1] << 16 | (uint64_t)h[2] << 8 | h[3];
        if (size == 1) { /* 64-bit size after the type */
            assert_int_equal(fread(h + 8, 1, 8, f), 8);
            size = 0;
            for (int k = 8; k < 16; k++)
                size = size << 8 | h[k];
        }
        if (memcmp(h + 4, "moov", 4) == 0 && moov < 0)
            moov = pos;
        if (memcmp(h + 4, "mdat", 4) == 0 && mdat < 0)
            mdat = pos;
        if (size == 0) /* to the end of the file */
            break;
        assert_true(size >= 8);
        pos += (long)size;
        assert_int_equal(fseek(f, pos, SEEK_SET), 0);
    }
    fclose(f);
    if (moov < 0 || mdat < 0)
        fail_msg("%s: top-level moov at %ld, mdat at %ld", path, moov, mdat);
    return moov < mdat;
}

/* Encodes n square frames of width x height at fps into path. */
static void write_squares(const char *path, int width, int height, int fps, int n)
{
    anet_error err;
    anet_error_reset(&err);
    anet_movie_desc d = desc_of(width, height, fps);
    anet_movie *m = anet_movie_open(path, &d, &err);
    if (m == NULL)
        fail_msg("open: %s", err.text);
    unsigned char *rgba = malloc((size_t)width * height * 4);
    assert_non_null(rgba);
    for (int i = 0; i < n; i++) {
        square_frame(rgba, width, height, i);
        if (anet_movie_frame(m, rgba, &err) != ANET_OK)
            fail_msg("frame %d: %s", i, err.text);
    }
    free(rgba);
    if (anet_movie_close(m, &err) != ANET_OK)
        fail_msg("close: %s", err.text);
    assert_int_equal(err.status, ANET_OK);
}

/* Mean and largest absolute difference of the RGB channels of a and b. */
static void rgb_difference(const unsigned char *a, const unsigned char *b, int width, int height,
                           double *mean, int *max)
{
    double sum = 0;
    *max = 0;
    for (size_t p = 0; p < (size_t)width * height; p++)
        for (int c = 0; c < 3; c++) {
            int d = abs(a[4 * p + c] - b[4 * p + c]);
            sum += d;
            if (d > *max)
                *max = d;
        }
    *mean = sum / (3.0 * width * height);
}

static void test_round_trip(void **state)
{
    (void)state;
    const char *path = tmp_path("squares.mp4");
    const int w = 64, h = 48, fps = 15, n = 30;
    write_squares(path, w, h, fps, n);
    assert_true(file_exists(path));
    scratch_assert_no_temporaries(tmpdir);

    decoded dec = {0};
    decode_file(path, fps, &dec);
    assert_int_equal(dec.codec, AV_CODEC_ID_H264);
    assert_int_equal(dec.pix_fmt, AV_PIX_FMT_YUV420P);
    assert_int_equal(dec.width, w);
    assert_int_equal(dec.height, h);
    assert_int_equal(dec.colorspace, AVCOL_SPC_BT709);
    assert_int_equal(dec.color_range, AVCOL_RANGE_MPEG);
    assert_int_equal(dec.n_frames, n);
    assert_true(dec.pts_exact);
    /* a multiple of fps, so 1/fps is a whole number of ticks */
    assert_int_equal(dec.time_base.num, 1);
    assert_int_equal(dec.time_base.den % fps, 0);
    /* exact: n / fps = 2 s, to the container's microsecond */
    assert_close(dec.duration, (double)n / fps, 1e-6);
    assert_close(dec.stream_duration, (double)n / fps, 1e-6);
    print_message("duration: container %.6f s, stream %.6f s, time base 1/%d\n", dec.duration,
                  dec.stream_duration, dec.time_base.den);

    /* the first frame, converted back. Against the input: the mean error
     * is small (flat white and a flat square survive the default crf
     * nearly exactly), but single pixels at the square's edges are off by
     * up to ~90 through 4:2:0 itself, which averages the square's chroma
     * with white's over 2x2 blocks (the square starts at odd x and y). So
     * the largest error is taken against the input passed through yuv420p
     * alone (no encoder): what x264 adds. At crf 20 that is a row of
     * ringing (43 here; 5 at the default crf 9, 0 at crf 0) along the
     * square's lower edge, a 143-level luma step from a saturated blue to
     * white, the hardest edge there is (the renderer's lines are
     * anti-aliased): the bound is 64, about a quarter of the step. The mean also picks frame 0
     * over frame 1 (the square one pixel further). */
    unsigned char *want = malloc((size_t)w * h * 4);
    assert_non_null(want);
    square_frame(want, w, h, 0);
    unsigned char *ref = through_yuv420p(want, w, h);
    double mean, mean_ref, mean_next;
    int max, max_ref, max_next;
    rgb_difference(dec.first, want, w, h, &mean, &max);
    rgb_difference(dec.first, ref, w, h, &mean_ref, &max_ref);
    print_message("first frame against the input: mean |difference| %.3f, max %d (of 255); "
                  "against yuv420p alone: mean %.3f, max %d\n",
                  mean, max, mean_ref, max_ref);
    assert_true(mean < 4.0);
    assert_true(max_ref < 64);
    square_frame(want, w, h, 1);
    rgb_difference(dec.first, want, w, h, &mean_next, &max_next);
    assert_true(mean < mean_next);
    free(ref);
    free(want);
    free(dec.first);

    assert_true(moov_before_mdat(path));
}

static void test_odd_size(void **state)
{
    (void)state;
    const int w = 65, h = 49;
    anet_error err;
    anet_error_reset(&err);
    anet_movie_desc d = desc_of(w, h, 10);
    const char *path = tmp_path("odd.mp4");
    anet_movie *m = anet_movie_open(path, &d, &err);
    assert_non_null(m);
    int ew = 0, eh = 0;
    anet_movie_size(m, &ew, &eh);
    assert_int_equal(ew, 64);
    assert_int_equal(eh, 48);
    /* white, the last column and row black: the crop drops them whole, a
     * scaled or shifted frame would darken the edges */
    unsigned char *rgba = malloc((size_t)w * h * 4);
    assert_non_null(rgba);
    memset(rgba, 255, (size_t)w * h * 4);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++)
            if (x == w - 1 || y == h - 1)
                memset(rgba + ((size_t)y * w + x) * 4, 0, 3);
    for (int i = 0; i < 5; i++)
        assert_int_equal(anet_movie_frame(m, rgba, &err), ANET_OK);
    assert_int_equal(anet_movie_close(m, &err), ANET_OK);
    scratch_assert_no_temporaries(tmpdir);

    decoded dec = {0};
    decode_file(path, 10, &dec);
    assert_int_equal(dec.width, 64);
    assert_int_equal(dec.height, 48);
    assert_int_equal(dec.n_frames, 5);
    unsigned char *white = malloc(64 * 48 * 4);
    assert_non_null(white);
    memset(white, 255, 64 * 48 * 4);
    double mean;
    int max;
    rgb_difference(dec.first, white, 64, 48, &mean, &max);
    assert_true(mean < 1.0);
    assert_true(max < 8);
    free(white);
    free(dec.first);
    free(rgba);
}

/* anet_movie_open of desc fails with ANET_EINPUT, leaving no file. */
static void expect_input_error(anet_movie_desc d, const char *needle)
{
    const char *path = tmp_path("bad.mp4");
    anet_error err;
    anet_error_reset(&err);
    assert_null(anet_movie_open(path, &d, &err));
    assert_int_equal(err.status, ANET_EINPUT);
    if (strstr(err.text, needle) == NULL)
        fail_msg("error '%s' does not mention '%s'", err.text, needle);
    assert_false(file_exists(path));
    scratch_assert_no_temporaries(tmpdir);
}

static void test_bad_settings(void **state)
{
    (void)state;
    anet_movie_desc d = desc_of(64, 48, 15);
    d.fps = 0;
    expect_input_error(d, "fps 0");
    d.fps = 241;
    expect_input_error(d, "fps 241");
    d = desc_of(64, 48, 15);
    d.crf = 52;
    expect_input_error(d, "crf 52");
    d = desc_of(64, 48, 15);
    d.preset = "x";
    expect_input_error(d, "unknown x264 preset 'x'");
    d = desc_of(1, 48, 15);
    expect_input_error(d, "size 1x48");
    d = desc_of(64, 48, 15);
    d.threads = -1;
    expect_input_error(d, "threads -1");

    /* the edges of the ranges are accepted */
    const anet_movie_desc good[] = {
        {64, 48, 1, 0, "ultrafast", 1},
        {64, 48, 240, 51, "placebo", 2},
        {2, 2, 30, -1, "medium", 0},
    };
    for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) {
        anet_error err;
        anet_error_reset(&err);
        anet_movie *m = anet_movie_open(tmp_path("good.mp4"), &good[i], &err);
        if (m == NULL)
            fail_msg("settings %zu: %s", i, err.text);
        anet_movie_abort(m);
    }
    assert_false(file_exists(tmp_path("good.mp4")));
    scratch_assert_no_temporaries(tmpdir);
}

/* The preset names are libx264's to judge (movie.c keeps no list): a name
 * it does not know is ANET_EINPUT "PATH: unknown x264 preset 'NAME'", not
 * a failure of the encoder (ANET_EIO); its names open and write a movie,
 * the slowest ("placebo", which the scene's list lacked) and the fastest
 * alike. */
static void test_presets_from_x264(void **state)
{
    (void)state;
    const char *bad = tmp_path("bad.mp4");
    char want[1200];
    snprintf(want, sizeof want, "%s: unknown x264 preset 'bogus'", bad);
    anet_movie_desc d = desc_of(32, 32, 10);
    d.preset = "bogus";
    expect_input_error(d, "unknown x264 preset 'bogus'");
    anet_error err;
    anet_error_reset(&err);
    assert_null(anet_movie_open(bad, &d, &err));
    assert_string_equal(err.text, want);

    const char *const good[] = {"placebo", "ultrafast"};
    unsigned char rgba[32 * 32 * 4];
    for (size_t i = 0; i < sizeof good / sizeof good[0]; i++) {
        const char *path = tmp_path("preset.mp4");
        d.preset = good[i];
        anet_error_reset(&err);
        anet_movie *m = anet_movie_open(path, &d, &err);
        if (m == NULL)
            fail_msg("preset %s: %s", good[i], err.text);
        for (int k = 0; k < 2; k++) {
            square_frame(rgba, 32, 32, k);
            assert_int_equal(anet_movie_frame(m, rgba, &err), ANET_OK);
        }
        if (anet_movie_close(m, &err) != ANET_OK)
            fail_msg("preset %s: close: %s", good[i], err.text);
        decoded dec = {0};
        decode_file(path, 10, &dec);
        assert_int_equal(dec.width, 32);
        assert_int_equal(dec.height, 32);
        assert_int_equal(dec.n_frames, 2);
        free(dec.first);
        assert_int_equal(remove(path), 0);
    }
    scratch_assert_no_temporaries(tmpdir);
}

static void test_missing_directory(void **state)
{
    (void)state;
    const char *path = tmp_path("missing/movie.mp4");
    anet_error err;
    anet_error_reset(&err);
    anet_movie_desc d = desc_of(64, 48, 15);
    assert_null(anet_movie_open(path, &d, &err));
    assert_int_equal(err.status, ANET_EIO);
    assert_non_null(strstr(err.text, path));
    assert_false(file_exists(path));
    assert_false(file_exists(tmp_path("missing")));
    scratch_assert_no_temporaries(tmpdir);
}

static void test_abort(void **state)
{
    (void)state;
    const char *path = tmp_path("aborted.mp4");
    anet_error err;
    anet_error_reset(&err);
    anet_movie_desc d = desc_of(64, 48, 15);
    unsigned char rgba[64 * 48 * 4];

    anet_movie *m = anet_movie_open(path, &d, &err);
    assert_non_null(m);
    anet_movie_abort(m); /* right after opening */
    assert_false(file_exists(path));
    scratch_assert_no_temporaries(tmpdir);

    m = anet_movie_open(path, &d, &err);
    assert_non_null(m);
    for (int i = 0; i < 20; i++) {
        square_frame(rgba, 64, 48, i);
        assert_int_equal(anet_movie_frame(m, rgba, &err), ANET_OK);
    }
    anet_movie_abort(m); /* with frames inside the encoder */
    assert_false(file_exists(path));
    scratch_assert_no_temporaries(tmpdir);

    anet_movie_abort(NULL);
    assert_int_equal(err.status, ANET_OK);
}

/* A directory where the movie should go: the rename fails at close, which
 * reports ANET_EIO and removes the temporary; the directory stays. */
static void test_close_onto_directory(void **state)
{
    (void)state;
    const char *path = tmp_path("a_directory.mp4");
    assert_int_equal(mkdir(path, 0777), 0);
    anet_error err;
    anet_error_reset(&err);
    anet_movie_desc d = desc_of(64, 48, 15);
    anet_movie *m = anet_movie_open(path, &d, &err);
    assert_non_null(m);
    unsigned char rgba[64 * 48 * 4];
    square_frame(rgba, 64, 48, 0);
    assert_int_equal(anet_movie_frame(m, rgba, &err), ANET_OK);
    assert_int_equal(anet_movie_close(m, &err), ANET_EIO);
    assert_int_equal(err.status, ANET_EIO);
    assert_non_null(strstr(err.text, "rename"));
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    assert_true(S_ISDIR(st.st_mode));
    scratch_assert_no_temporaries(tmpdir);
    assert_int_equal(rmdir(path), 0);
}

#define LATTICE_MARGIN 8 /* > the largest displacement, 6 px, plus one */

/* The undeformed picture the lattice frames sample, width x height RGBA: a
 * triangular lattice (spacing 32 px) of anti-aliased links 2 px wide in
 * three colours (picked per link by a hash) on white. */
static void lattice_reference(unsigned char *rgba, int width, int height)
{
    const float a = 32.0f, hs = a * 0.8660254f;
    const float nx[3] = {0.0f, 0.8660254f, -0.8660254f}, ny[3] = {1.0f, 0.5f, 0.5f};
    const float tx[3] = {1.0f, -0.5f, 0.5f}, ty[3] = {0.0f, 0.8660254f, 0.8660254f};
    static const unsigned char colour[4][3] = {
        {110, 110, 110}, {200, 40, 40}, {40, 80, 200}, {110, 110, 110}};
    for (int y = 0; y < height; y++)
        for (int x = 0; x < width; x++) {
            float r = 255, g = 255, b = 255;
            for (int k = 0; k < 3; k++) {
                float s = (x * nx[k] + y * ny[k]) / hs;
                float line = floorf(s + 0.5f);
                float cover = 1.5f - fabsf(s - line) * hs; /* 2 px wide, 1 px ramp */
                if (cover <= 0)
                    continue;
                if (cover > 1)
                    cover = 1;
                int seg = (int)floorf((x * tx[k] + y * ty[k]) / a);
                unsigned hash = (unsigned)(k * 7919 + (int)line * 104729 + seg * 1299709);
                const unsigned char *c = colour[(hash >> 3) & 3];
                r += cover * (c[0] - r);
                g += cover * (c[1] - g);
                b += cover * (c[2] - b);
            }
            unsigned char *p = rgba + ((size_t)y * width + x) * 4;
            p[0] = (unsigned char)r;
            p[1] = (unsigned char)g;
            p[2] = (unsigned char)b;
            p[3] = 255;
        }
}

/* Frame t of the lattice movie, width x height: the reference (width and
 * height plus 2 LATTICE_MARGIN) resampled bilinearly through a smooth
 * displacement of up to 6 px that changes every frame, so the links sway by
 * fractions of a pixel like the renderer's output of a running network. */
static void lattice_frame(unsigned char *rgba, const unsigned char *ref, int width, int height,
                          int t)
{
    const int rw = width + 2 * LATTICE_MARGIN;
    /* displacements in 1/256 px; the margin keeps the coordinates positive */
    int *dy = malloc(sizeof(int) * width);
    assert_non_null(dy);
    for (int x = 0; x < width; x++)
        dy[x] = (int)lrintf(256 * 6.0f * sinf(0.009f * x - 0.05f * t)) + 256 * LATTICE_MARGIN;
    for (int y = 0; y < height; y++) {
        int dx = (int)lrintf(256 * 6.0f * sinf(0.011f * y + 0.07f * t)) + 256 * LATTICE_MARGIN;
        for (int x = 0; x < width; x++) {
            int fx = 256 * x + dx, fy = 256 * y + dy[x];
            int ix = fx >> 8, iy = fy >> 8, wx = fx & 255, wy = fy & 255;
            const unsigned char *p = ref + ((size_t)iy * rw + ix) * 4;
            const unsigned char *q = p + (size_t)rw * 4;
            unsigned char *o = rgba + ((size_t)y * width + x) * 4;
            for (int c = 0; c < 3; c++) {
                int top = p[c] * (256 - wx) + p[4 + c] * wx;
                int bottom = q[c] * (256 - wx) + q[4 + c] * wx;
                o[c] = (unsigned char)((top * (256 - wy) + bottom * wy) >> 16);
            }
            o[3] = 255;
        }
    }
    free(dy);
}

static double seconds_since(const struct timespec *t0)
{
    struct timespec t1;
    clock_gettime(CLOCK_MONOTONIC, &t1);
    return (t1.tv_sec - t0->tv_sec) + 1e-9 * (t1.tv_nsec - t0->tv_nsec);
}

#define LATTICE_RING 15 /* frames drawn before the timing */

/* 300 frames of 1280x720 with the default settings (veryfast, crf 9, all
 * threads); prints frames per second (wall time) and the CPU time of the
 * process per frame. Not asserted. The frames are drawn before the clock
 * starts, LATTICE_RING of them played forwards and backwards (0..14..1..),
 * so the motion never stops and the figure is the encoder's alone: drawing
 * while x264's threads work would share the cores with them. */
static void test_speed_720p(void **state)
{
    (void)state;
    const int w = 1280, h = 720, n = 300;
    const char *path = tmp_path("lattice.mp4");
    unsigned char *ref = malloc((size_t)(w + 2 * LATTICE_MARGIN) * (h + 2 * LATTICE_MARGIN) * 4);
    assert_non_null(ref);
    lattice_reference(ref, w + 2 * LATTICE_MARGIN, h + 2 * LATTICE_MARGIN);
    unsigned char *ring[LATTICE_RING];
    for (int k = 0; k < LATTICE_RING; k++) {
        ring[k] = malloc((size_t)w * h * 4);
        assert_non_null(ring[k]);
        lattice_frame(ring[k], ref, w, h, k);
    }
    free(ref);
    anet_error err;
    anet_error_reset(&err);
    anet_movie_desc d = desc_of(w, h, 30);
    struct timespec t0, c0, c1;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c0);
    clock_gettime(CLOCK_MONOTONIC, &t0);
    anet_movie *m = anet_movie_open(path, &d, &err);
    assert_non_null(m);
    for (int i = 0; i < n; i++) {
        int p = i % (2 * LATTICE_RING - 2);
        int k = p < LATTICE_RING ? p : 2 * LATTICE_RING - 2 - p;
        if (anet_movie_frame(m, ring[k], &err) != ANET_OK)
            fail_msg("frame %d: %s", i, err.text);
    }
    assert_int_equal(anet_movie_close(m, &err), ANET_OK);
    double wall = seconds_since(&t0);
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &c1);
    double cpu = (c1.tv_sec - c0.tv_sec) + 1e-9 * (c1.tv_nsec - c0.tv_nsec);
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    print_message("%d frames of %dx%d, %s crf %d, all threads: %.1f frames/s "
                  "(%.2f s wall, %.1f ms CPU a frame), %.0f kB\n",
                  n, w, h, ANET_MOVIE_DEFAULT_PRESET, ANET_MOVIE_DEFAULT_CRF, n / wall, wall,
                  1000 * cpu / n, st.st_size / 1000.0);
    for (int k = 0; k < LATTICE_RING; k++)
        free(ring[k]);
    assert_int_equal(remove(path), 0);
}

/* The frames of a square movie come back in order: decoded frame i is
 * nearer input frame i than input frames i - 1 and i + 1 (the square moves
 * a pixel a frame, so any swap or repeat shows). The frames are written
 * from one buffer, overwritten as soon as anet_movie_frame returns. */
static void test_frame_order(void **state)
{
    (void)state;
    const char *path = tmp_path("order.mp4");
    const int w = 64, h = 48, fps = 15, n = 40;
    write_squares(path, w, h, fps, n);
    decoded dec = {.keep = n};
    decode_file(path, fps, &dec);
    assert_int_equal(dec.n_frames, n);
    assert_true(dec.pts_exact);
    unsigned char *want = malloc((size_t)w * h * 4);
    assert_non_null(want);
    for (int i = 0; i < n; i++) {
        double d[3];
        for (int k = -1; k <= 1; k++) {
            int max;
            d[k + 1] = INFINITY;
            if (i + k < 0 || i + k >= n)
                continue;
            square_frame(want, w, h, i + k);
            rgb_difference(dec.all[i], want, w, h, &d[k + 1], &max);
        }
        if (!(d[1] < d[0] && d[1] < d[2]))
            fail_msg("decoded frame %d: mean difference to inputs %d, %d, %d: %.3f %.3f %.3f", i,
                     i - 1, i, i + 1, d[0], d[1], d[2]);
        free(dec.all[i]);
    }
    free(want);
    free(dec.first);
}

/* Writes the n frames to path with settings d, sleeping pause_ms after
 * each anet_movie_frame (0: none, the queue stays full). */
static void write_frames(const char *path, const anet_movie_desc *d, unsigned char *const *frames,
                         int n, int pause_ms)
{
    anet_error err;
    anet_error_reset(&err);
    anet_movie *m = anet_movie_open(path, d, &err);
    if (m == NULL)
        fail_msg("open: %s", err.text);
    for (int i = 0; i < n; i++) {
        if (anet_movie_frame(m, frames[i], &err) != ANET_OK)
            fail_msg("frame %d: %s", i, err.text);
        if (pause_ms > 0) {
            struct timespec ts = {0, pause_ms * 1000000L};
            nanosleep(&ts, NULL);
        }
    }
    if (anet_movie_close(m, &err) != ANET_OK)
        fail_msg("close: %s", err.text);
}

/* The whole file, malloc'ed; *size its length. */
static unsigned char *read_all(const char *path, long *size)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    assert_int_equal(fseek(f, 0, SEEK_END), 0);
    *size = ftell(f);
    assert_true(*size > 0);
    rewind(f);
    unsigned char *buf = malloc((size_t)*size);
    assert_non_null(buf);
    assert_int_equal(fread(buf, 1, (size_t)*size, f), (size_t)*size);
    fclose(f);
    return buf;
}

static void assert_same_file(const char *a, const char *b)
{
    long na, nb;
    unsigned char *fa = read_all(a, &na), *fb = read_all(b, &nb);
    if (na != nb)
        fail_msg("%s is %ld bytes, %s %ld", a, na, b, nb);
    for (long k = 0; k < na; k++)
        if (fa[k] != fb[k])
            fail_msg("%s and %s differ first at byte %ld of %ld", a, b, k, na);
    free(fa);
    free(fb);
}

/* The same frames and settings give the same file, byte for byte, whether
 * the caller outruns the encoding thread (the queue full, every
 * anet_movie_frame waiting) or lags behind it (the queue empty, the thread
 * waiting for each frame): the frames are encoded in order by the same
 * calls as a sequential encoder's, and x264 is deterministic for fixed
 * settings and thread count. With the default threads (x264's frame
 * threads), and with threads = 1; an odd size too (cropped to 256 x 144).
 *
 * The width is a multiple of 128 on purpose: x264 0.164 on a CPU with
 * AVX-512 reads memory it never wrote when the width is not a multiple of
 * 128 pixels (8 macroblocks), found at 64, 320, 336, 480 and 960, and its
 * output then depends on what that memory held: two movies of the same
 * frames in one process (where freed memory is reused) can differ by a
 * few bytes, with threads = 1 and with the sequential encoder of earlier
 * versions too (MALLOC_PERTURB_ changes the file; x264-params asm=AVX2 or
 * no-mbtree=1 make it stable; docs/movies.md). Widths of 128 k pixels,
 * 1280 and 1920 among them, are stable. */
static void test_same_bytes(void **state)
{
    (void)state;
    const int w = 257, h = 145, n = 40;
    unsigned char *ref = malloc((size_t)(w + 2 * LATTICE_MARGIN) * (h + 2 * LATTICE_MARGIN) * 4);
    assert_non_null(ref);
    lattice_reference(ref, w + 2 * LATTICE_MARGIN, h + 2 * LATTICE_MARGIN);
    unsigned char *frames[40];
    for (int i = 0; i < n; i++) {
        frames[i] = malloc((size_t)w * h * 4);
        assert_non_null(frames[i]);
        lattice_frame(frames[i], ref, w, h, 3 * i);
    }
    free(ref);
    for (int threads = 0; threads <= 1; threads++) {
        anet_movie_desc d = desc_of(w, h, 30);
        d.threads = threads;
        const char *fast = tmp_path("same_fast.mp4"), *slow = tmp_path("same_slow.mp4"),
                   *again = tmp_path("same_again.mp4");
        write_frames(fast, &d, frames, n, 0);
        write_frames(slow, &d, frames, n, 8);
        write_frames(again, &d, frames, n, 0);
        assert_same_file(fast, slow);
        assert_same_file(fast, again);
        decoded dec = {0};
        decode_file(fast, 30, &dec);
        assert_int_equal(dec.n_frames, n);
        assert_int_equal(dec.width, w - 1);
        assert_int_equal(dec.height, h - 1);
        assert_true(dec.pts_exact);
        free(dec.first);
        assert_int_equal(remove(fast), 0);
        assert_int_equal(remove(slow), 0);
        assert_int_equal(remove(again), 0);
    }
    for (int i = 0; i < n; i++)
        free(frames[i]);
    scratch_assert_no_temporaries(tmpdir);
}

/* A frame of grey noise, new at every call (*r: the generator's state). */
static void noise_frame(unsigned char *rgba, int width, int height, uint32_t *r)
{
    for (size_t p = 0; p < (size_t)width * height; p++) {
        *r = *r * 1664525u + 1013904223u;
        memset(rgba + 4 * p, (int)(*r >> 24), 3);
        rgba[4 * p + 3] = 255;
    }
}

/* A failure inside the encoding thread: the process may write at most
 * 64 kB to a file (RLIMIT_FSIZE, SIGXFSZ ignored, so write(2) fails with
 * EFBIG), and frames of noise fill that within a few packets. The muxer's
 * write fails in the thread; the next anet_movie_frame reports it
 * (ANET_EIO naming the path and the frame), every later one and
 * anet_movie_close report it again, and no file is left. A second movie
 * fails during the frames or the flush at close, whichever comes first:
 * close reports ANET_EIO either way. */
static void test_worker_failure(void **state)
{
    (void)state;
    const int w = 320, h = 240;
    unsigned char *noise = malloc((size_t)w * h * 4);
    assert_non_null(noise);
    uint32_t r = 12345;
    struct rlimit old;
    assert_int_equal(getrlimit(RLIMIT_FSIZE, &old), 0);
    void (*old_handler)(int) = signal(SIGXFSZ, SIG_IGN);
    assert_true(old_handler != SIG_ERR);
    struct rlimit lim = {64 * 1024, old.rlim_max};
    assert_int_equal(setrlimit(RLIMIT_FSIZE, &lim), 0);

    const char *path = tmp_path("too_big.mp4");
    anet_error err;
    anet_error_reset(&err);
    anet_movie_desc d = desc_of(w, h, 30);
    anet_movie *m = anet_movie_open(path, &d, &err);
    int failed_at = -1, rc = ANET_OK;
    if (m != NULL)
        for (int i = 0; i < 300 && failed_at < 0; i++) {
            noise_frame(noise, w, h, &r);
            if ((rc = anet_movie_frame(m, noise, &err)) != ANET_OK)
                failed_at = i;
        }
    anet_error again, closing, late;
    anet_error_reset(&again);
    anet_error_reset(&closing);
    anet_error_reset(&late);
    int rc_again = m ? anet_movie_frame(m, noise, &again) : ANET_OK;
    int rc_close = m ? anet_movie_close(m, &closing) : ANET_OK;

    anet_movie *m2 = anet_movie_open(tmp_path("too_big_2.mp4"), &d, &late);
    int rc_late = ANET_OK;
    for (int i = 0; m2 != NULL && i < 3 && rc_late == ANET_OK; i++) {
        noise_frame(noise, w, h, &r);
        rc_late = anet_movie_frame(m2, noise, &late);
    }
    if (m2 != NULL && rc_late == ANET_OK)
        rc_late = anet_movie_close(m2, &late);
    else
        anet_movie_abort(m2);

    assert_int_equal(setrlimit(RLIMIT_FSIZE, &old), 0);
    signal(SIGXFSZ, old_handler);
    free(noise);

    if (m == NULL)
        fail_msg("open: %s", err.text);
    if (failed_at < 0)
        fail_msg("300 frames of noise went through within 64 kB");
    print_message("failed at frame call %d: %s\n", failed_at, err.text);
    assert_int_equal(rc, ANET_EIO);
    assert_int_equal(err.status, ANET_EIO);
    assert_non_null(strstr(err.text, path));
    assert_non_null(strstr(err.text, "cannot encode frame"));
    assert_int_equal(rc_again, ANET_EIO);
    assert_string_equal(again.text, err.text);
    assert_int_equal(rc_close, ANET_EIO);
    assert_string_equal(closing.text, err.text);
    assert_false(file_exists(path));
    assert_int_equal(rc_late, ANET_EIO);
    print_message("second movie: %s\n", late.text);
    assert_false(file_exists(tmp_path("too_big_2.mp4")));
    scratch_assert_no_temporaries(tmpdir);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip),           cmocka_unit_test(test_odd_size),
        cmocka_unit_test(test_bad_settings),         cmocka_unit_test(test_presets_from_x264),
        cmocka_unit_test(test_missing_directory),    cmocka_unit_test(test_abort),
        cmocka_unit_test(test_close_onto_directory), cmocka_unit_test(test_frame_order),
        cmocka_unit_test(test_same_bytes),           cmocka_unit_test(test_worker_failure),
        cmocka_unit_test(test_speed_720p),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
