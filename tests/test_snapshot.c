/* Snapshot outputs end to end: a run with outputs.snapshot writes PNGs that
 * read back with the right size, text chunks (time, renderer, resolved
 * scene, version) and colours (white background, blue passive and red
 * active links); bad paths and late times are clear errors with no partial
 * file left. */
#include "testutil.h"

#include <dirent.h>
#include <string.h>
#include <unistd.h>

#include <libavcodec/avcodec.h>
#include <libavformat/avformat.h>
#include <libswscale/swscale.h>

#include "compare/compare.h"
#include "compare/golden.h"
#include "io/png.h"
#include "render/colormap.h"
#include "render/render.h"
#include "run/images.h"
#include "run/run.h"
#include "sim/lattice.h"

static char root[256];

/* A snapshot's keys that turn its text, legend and scale bar off. */
#define NO_MARKS "overlay=\"\"; legend=false; scale_bar=false;"

static int setup(void **state)
{
    (void)state;
    return scratch_make(root, "test_snapshot");
}

static int teardown(void **state)
{
    (void)state;
    return scratch_remove(root);
}

static const char *text_of(const anet_png_image *img, const char *key)
{
    for (int i = 0; i < img->n_text; i++)
        if (strcmp(img->text[i].key, key) == 0)
            return img->text[i].value;
    return NULL;
}

static int no_temporaries(const char *dir)
{
    DIR *d = opendir(dir);
    if (d == NULL)
        return 1;
    struct dirent *e;
    int ok = 1;
    while ((e = readdir(d)) != NULL)
        if (strstr(e->d_name, ".tmp-") != NULL)
            ok = 0;
    closedir(d);
    return ok;
}

static void snapshots_written(void **state)
{
    (void)state;
    const char *sets[] = {
        "network.rows=8",
        "network.cols=9",
        "activity.pattern=\"core\"",
        "activity.phi=0.25",
        "protocol=({time=2.0;})",
        "outputs.snapshot=({file=\"a.png\"; at=0.0; width=160; height=120; link_width=3.0;},"
        " {file=\"b.png\"; width=97; height=61; view=\"fit\"; node_radius=2.0;})"};
    anet_sim *sim = make_sim(sets, 6);
    anet_error err;
    anet_error_reset(&err);
    char dir[512];
    snprintf(dir, sizeof dir, "%s/ok", root);
    anet_run_desc desc = {dir, "test", NULL, NULL, NULL, 0, 0, NULL, NULL};
    assert_int_equal(anet_run_scene(sim->scene, sim, &desc, &err), ANET_OK);
    const struct {
        const char *file, *time;
        int w, h;
    } want[] = {{"a.png", "0", 160, 120}, {"b.png", "2", 97, 61}};
    for (int k = 0; k < 2; k++) {
        char path[600];
        snprintf(path, sizeof path, "%s/%s", dir, want[k].file);
        anet_png_image img = {0};
        assert_int_equal(anet_png_read(path, &img, &err), ANET_OK);
        assert_int_equal(img.width, want[k].w);
        assert_int_equal(img.height, want[k].h);
        assert_non_null(text_of(&img, "anet:time"));
        assert_string_equal(text_of(&img, "anet:time"), want[k].time);
        assert_non_null(text_of(&img, "anet:renderer"));
        assert_true(strlen(text_of(&img, "anet:renderer")) > 3);
        assert_non_null(text_of(&img, "Software"));
        assert_non_null(strstr(text_of(&img, "Software"), ANET_VERSION));
        const char *sc = text_of(&img, "anet:scene");
        assert_non_null(sc);
        assert_non_null(strstr(sc, "rows = 8;"));
        /* the corner is background; passive links are blue (b > r), active
         * ones red or, OFF, pale red (r > b); count both, and the pixels
         * in the documented colours themselves (within 2/255: the lines'
         * centres), passive #1f59d9 and active ON #d91a1a or OFF #f2a6a6 */
        const unsigned char *p = img.rgba;
        assert_true(p[0] == 255 && p[1] == 255 && p[2] == 255);
        static const unsigned char doc[3][3] = {{31, 89, 217}, {217, 26, 26}, {242, 166, 166}};
        int blue = 0, red = 0, exact[3] = {0, 0, 0};
        for (int i = 0; i < img.width * img.height; i++) {
            const unsigned char *q = img.rgba + 4 * i;
            blue += q[2] > q[0] + 60;
            red += q[0] > q[2] + 60;
            for (int c = 0; c < 3; c++)
                exact[c] += abs(q[0] - doc[c][0]) <= 2 && abs(q[1] - doc[c][1]) <= 2 &&
                            abs(q[2] - doc[c][2]) <= 2;
        }
        print_message("%s: %d blue, %d red pixels; %d passive, %d ON, %d OFF in the documented "
                      "colours\n",
                      want[k].file, blue, red, exact[0], exact[1], exact[2]);
        assert_true(blue > 50);
        assert_true(red > 5);
        for (int c = 0; c < 3; c++) /* both states are drawn, at P = 0.5 */
            assert_true(exact[c] > 0);
        anet_png_image_free(&img);
    }
    assert_true(no_temporaries(dir));
    free_sim(sim);
}

/* A run's snapshot in the documented default colours (docs/rendering.md,
 * written here as literals, not taken from the code): a 6 x 6 sheet whose
 * links are all passive, all active and ON, or all active and OFF (frozen
 * switching, p_on 1 or 0), drawn 24 px wide so that they cover the
 * sheet's inside; the 9 x 9 pixels at the picture's centre are the
 * colour within 2/255. */
static void run_snapshot_colours(void **state)
{
    (void)state;
    static const struct {
        const char *phi, *p_on, *what;
        unsigned char rgb[3];
    } cases[] = {{"activity.phi=0.0", "activity.p_on=1.0", "passive #1f59d9", {31, 89, 217}},
                 {"activity.phi=1.0", "activity.p_on=1.0", "active ON #d91a1a", {217, 26, 26}},
                 {"activity.phi=1.0", "activity.p_on=0.0", "active OFF #f2a6a6", {242, 166, 166}}};
    for (size_t c = 0; c < sizeof cases / sizeof *cases; c++) {
        const char *sets[] = {"network.rows=6",
                              "network.cols=6",
                              "network.jitter=0.0",
                              "activity.pattern=\"uniform\"",
                              cases[c].phi,
                              cases[c].p_on,
                              "activity.switching=\"frozen\"",
                              "protocol=({time=0.1;})",
                              "outputs.snapshot=({file=\"c.png\"; at=0.0; width=160; height=120; "
                              "link_width=24.0; " NO_MARKS "})"};
        anet_sim *sim = make_sim(sets, (int)(sizeof sets / sizeof *sets));
        anet_error err;
        anet_error_reset(&err);
        char dir[512], path[600];
        snprintf(dir, sizeof dir, "%s/colours%zu", root, c);
        anet_run_desc desc = {dir, "test", NULL, NULL, NULL, 0, 0, NULL, NULL};
        assert_int_equal(anet_run_scene(sim->scene, sim, &desc, &err), ANET_OK);
        snprintf(path, sizeof path, "%s/c.png", dir);
        anet_png_image img = {0};
        assert_int_equal(anet_png_read(path, &img, &err), ANET_OK);
        const unsigned char *corner = img.rgba;
        if (corner[0] != 255 || corner[1] != 255 || corner[2] != 255)
            fail_msg("%s: the corner is (%d, %d, %d), not the background #ffffff", cases[c].what,
                     corner[0], corner[1], corner[2]);
        for (int row = img.height / 2 - 4; row <= img.height / 2 + 4; row++)
            for (int col = img.width / 2 - 4; col <= img.width / 2 + 4; col++) {
                const unsigned char *q = img.rgba + 4 * ((size_t)row * img.width + col);
                for (int k = 0; k < 3; k++)
                    if (abs(q[k] - cases[c].rgb[k]) > 2)
                        fail_msg("%s: pixel (col %d, row %d) = (%d, %d, %d), expected (%d, %d, "
                                 "%d) within 2",
                                 cases[c].what, col, row, q[0], q[1], q[2], cases[c].rgb[0],
                                 cases[c].rgb[1], cases[c].rgb[2]);
            }
        anet_png_image_free(&img);
        free_sim(sim);
    }
}

static void bad_snapshot_outputs(void **state)
{
    (void)state;
    /* a snapshot after the end of the run: input error before anything runs */
    const char *late[] = {"network.rows=4", "network.cols=4", "protocol=({time=1.0;})",
                          "outputs.snapshot=({file=\"x.png\"; at=5.0;})"};
    anet_sim *sim = make_sim(late, 4);
    anet_error err;
    anet_error_reset(&err);
    char dir[512];
    snprintf(dir, sizeof dir, "%s/late", root);
    anet_run_desc desc = {dir, "test", NULL, NULL, NULL, 0, 0, NULL, NULL};
    assert_int_equal(anet_run_scene(sim->scene, sim, &desc, &err), ANET_EINPUT);
    assert_non_null(strstr(err.text, "outputs.snapshot.[0].at"));
    free_sim(sim);
    /* an image path in a directory that does not exist: I/O error, no file */
    const char *bad[] = {"network.rows=4", "network.cols=4", "protocol=({time=1.0;})",
                         "outputs.snapshot=({file=\"no/such/dir/x.png\";})"};
    sim = make_sim(bad, 4);
    anet_error_reset(&err);
    snprintf(dir, sizeof dir, "%s/bad", root);
    desc.outdir = dir;
    assert_int_equal(anet_run_scene(sim->scene, sim, &desc, &err), ANET_EIO);
    assert_non_null(strstr(err.text, "x.png"));
    char path[600];
    snprintf(path, sizeof path, "%s/no/such/dir/x.png", dir);
    assert_int_equal(access(path, F_OK), -1);
    assert_true(no_temporaries(dir));
    free_sim(sim);
}

/* Decodes the movie at path: its codec, pixel format, size, frame count and
 * duration, and the first frame as RGBA (malloc'd into *first). */
typedef struct {
    enum AVCodecID codec;
    int format, width, height, frames;
    double duration;
    unsigned char *first;
} decoded;

static int decode(const char *path, decoded *d)
{
    memset(d, 0, sizeof *d);
    AVFormatContext *fc = NULL;
    if (avformat_open_input(&fc, path, NULL, NULL) < 0)
        return -1;
    avformat_find_stream_info(fc, NULL);
    int si = av_find_best_stream(fc, AVMEDIA_TYPE_VIDEO, -1, -1, NULL, 0);
    if (si < 0) {
        avformat_close_input(&fc);
        return -1;
    }
    const AVStream *st = fc->streams[si];
    const AVCodec *c = avcodec_find_decoder(st->codecpar->codec_id);
    AVCodecContext *cc = avcodec_alloc_context3(c);
    avcodec_parameters_to_context(cc, st->codecpar);
    avcodec_open2(cc, c, NULL);
    d->codec = st->codecpar->codec_id;
    d->format = st->codecpar->format;
    d->width = st->codecpar->width;
    d->height = st->codecpar->height;
    d->duration = fc->duration / (double)AV_TIME_BASE;
    AVPacket *pk = av_packet_alloc();
    AVFrame *f = av_frame_alloc();
    for (int more = 1; more;) {
        int rc = av_read_frame(fc, pk);
        if (rc < 0) {
            avcodec_send_packet(cc, NULL); /* drain */
            more = 0;
        } else if (pk->stream_index == si) {
            avcodec_send_packet(cc, pk);
        }
        av_packet_unref(pk);
        while (avcodec_receive_frame(cc, f) == 0) {
            if (d->frames == 0) {
                d->first = malloc((size_t)f->width * f->height * 4);
                struct SwsContext *sw =
                    sws_getContext(f->width, f->height, f->format, f->width, f->height,
                                   AV_PIX_FMT_RGBA, SWS_BILINEAR, NULL, NULL, NULL);
                /* the movie is tagged BT.709, limited range (docs/movies.md) */
                const int *cs = sws_getCoefficients(SWS_CS_ITU709);
                sws_setColorspaceDetails(sw, cs, 0, sws_getCoefficients(SWS_CS_DEFAULT), 1, 0,
                                         1 << 16, 1 << 16);
                uint8_t *dst[1] = {d->first};
                int ls[1] = {f->width * 4};
                sws_scale(sw, (const uint8_t *const *)f->data, f->linesize, 0, f->height, dst, ls);
                sws_freeContext(sw);
            }
            d->frames++;
        }
    }
    av_frame_free(&f);
    av_packet_free(&pk);
    avcodec_free_context(&cc);
    avformat_close_input(&fc);
    return 0;
}

/* The image rgba (w x h) after a trip through yuv420p and back, BT.709
 * limited range both ways, as the movie stores it: the loss of chroma
 * subsampling alone, without the encoder's. */
static unsigned char *yuv420_round_trip(const unsigned char *rgba, int w, int h)
{
    unsigned char *out = malloc((size_t)w * h * 4);
    AVFrame *f = av_frame_alloc();
    f->format = AV_PIX_FMT_YUV420P;
    f->width = w;
    f->height = h;
    av_frame_get_buffer(f, 0);
    const int *cs = sws_getCoefficients(SWS_CS_ITU709);
    struct SwsContext *to = sws_getContext(w, h, AV_PIX_FMT_RGBA, w, h, AV_PIX_FMT_YUV420P,
                                           SWS_BILINEAR, NULL, NULL, NULL);
    sws_setColorspaceDetails(to, sws_getCoefficients(SWS_CS_DEFAULT), 1, cs, 0, 0, 1 << 16,
                             1 << 16);
    const uint8_t *src[1] = {rgba};
    int sl[1] = {w * 4};
    sws_scale(to, src, sl, 0, h, f->data, f->linesize);
    struct SwsContext *back = sws_getContext(w, h, AV_PIX_FMT_YUV420P, w, h, AV_PIX_FMT_RGBA,
                                             SWS_BILINEAR, NULL, NULL, NULL);
    sws_setColorspaceDetails(back, cs, 0, sws_getCoefficients(SWS_CS_DEFAULT), 1, 0, 1 << 16,
                             1 << 16);
    uint8_t *dst[1] = {out};
    sws_scale(back, (const uint8_t *const *)f->data, f->linesize, 0, h, dst, sl);
    sws_freeContext(to);
    sws_freeContext(back);
    av_frame_free(&f);
    return out;
}

static double mean_difference(const unsigned char *a, const unsigned char *b, int n)
{
    double sum = 0;
    for (int i = 0; i < n; i++)
        for (int ch = 0; ch < 3; ch++)
            sum += fabs((double)a[4 * i + ch] - b[4 * i + ch]);
    return sum / (3.0 * n);
}

/* Runs sim's scene into root/sub (its path into dir): the run's status. */
static int run_in(anet_sim *sim, const char *sub, char *dir, size_t n, anet_error *err)
{
    anet_error_reset(err);
    snprintf(dir, n, "%s/%s", root, sub);
    anet_run_desc desc = {dir, "test", NULL, NULL, NULL, 0, 0, NULL, NULL};
    return anet_run_scene(sim->scene, sim, &desc, err);
}

static void run_ok(anet_sim *sim, const char *sub, char *dir, size_t n)
{
    anet_error err;
    if (run_in(sim, sub, dir, n, &err) != ANET_OK)
        fail_msg("run: %s", err.text);
}

/* Runs sim's scene into root/sub (its path into dir) and frees sim. */
static void run_once(anet_sim *sim, const char *sub, char *dir, size_t n)
{
    run_ok(sim, sub, dir, n);
    free_sim(sim);
}

/* Runs sim's scene into root/sub, frees sim and decodes the run's movie
 * file into d. */
static void run_movie(anet_sim *sim, const char *sub, const char *file, decoded *d)
{
    char dir[512], path[700];
    run_once(sim, sub, dir, sizeof dir);
    snprintf(path, sizeof path, "%s/%s", dir, file);
    assert_int_equal(decode(path, d), 0);
}

static void read_png(const char *dir, const char *file, anet_png_image *img)
{
    char path[700];
    anet_error err;
    anet_error_reset(&err);
    snprintf(path, sizeof path, "%s/%s", dir, file);
    if (anet_png_read(path, img, &err) != ANET_OK)
        fail_msg("%s", err.text);
}

/* A movie decoded back: H.264, yuv420p, a frame every `every` from 0 to the
 * end (frames follow simulated time), duration frames/fps, and its first
 * frame the snapshot at t = 0 drawn with the same settings: closer to it
 * than to the last snapshot, and within the loss of 4:2:0 chroma
 * subsampling (measured on the snapshot itself) plus 3/255 for the encoder
 * at the default crf. Thin coloured lines on white make 4:2:0 lossy. The snapshots
 * carry the movie's default overlay text, so its frames and they match. */
static void movie_written(void **state)
{
    (void)state;
    const char *sets[] = {
        "network.rows=8",
        "network.cols=9",
        "activity.pattern=\"core\"",
        "activity.phi=0.25",
        "dynamics.dt=0.02",
        "protocol=({time=3.0;})",
        "outputs.movie={file=\"m.mp4\"; every=0.25; fps=10; width=160; height=120; "
        "font_size=12;}",
        "outputs.snapshot=({file=\"t0.png\"; at=0.0; width=160; height=120; font_size=12;"
        " overlay=\"t = {t}   f = {f}   Rg = {rg}\";},"
        " {file=\"end.png\"; width=160; height=120; font_size=12;"
        " overlay=\"t = {t}   f = {f}   Rg = {rg}\";})"};
    anet_sim *sim = make_sim(sets, 8);
    anet_error err;
    anet_error_reset(&err);
    char dir[512], path[600];
    run_ok(sim, "movie", dir, sizeof dir);
    snprintf(path, sizeof path, "%s/m.mp4", dir);
    decoded d;
    assert_int_equal(decode(path, &d), 0);
    assert_int_equal(d.codec, AV_CODEC_ID_H264);
    assert_int_equal(d.format, AV_PIX_FMT_YUV420P);
    assert_int_equal(d.width, 160);
    assert_int_equal(d.height, 120);
    assert_int_equal(d.frames, 13);            /* t = 0, 0.25, ..., 3.0 */
    assert_close(d.duration, 13 / 10.0, 1e-6); /* frames / fps, exact */
    anet_png_image t0 = {0}, end = {0};
    snprintf(path, sizeof path, "%s/t0.png", dir);
    assert_int_equal(anet_png_read(path, &t0, &err), ANET_OK);
    snprintf(path, sizeof path, "%s/end.png", dir);
    assert_int_equal(anet_png_read(path, &end, &err), ANET_OK);
    int n = 160 * 120;
    unsigned char *sub = yuv420_round_trip(t0.rgba, 160, 120);
    double e_movie = mean_difference(d.first, t0.rgba, n);
    double e_sub = mean_difference(sub, t0.rgba, n);
    double e_end = mean_difference(d.first, end.rgba, n);
    print_message("first frame vs t0 snapshot %.2f/255 (4:2:0 alone %.2f), vs end %.2f\n", e_movie,
                  e_sub, e_end);
    assert_true(e_movie <= e_sub + 3.0);
    assert_true(e_movie < e_end);
    free(sub);
    anet_png_image_free(&t0);
    anet_png_image_free(&end);
    free(d.first);
    assert_true(no_temporaries(dir));
    free_sim(sim);
}

static int is_red_end(const unsigned char *q)
{
    return q[0] > 150 && q[1] < 60 && q[2] < 80;
}

static anet_sim *stretched(const char **sets, int n, double e)
{
    anet_sim *sim = make_sim(sets, n);
    for (int i = 0; i < sim->lat->n_nodes; i++) {
        sim->x[i] = (1 + e) * sim->lat->x0[i];
        sim->y[i] = (1 + e) * sim->lat->y0[i];
    }
    return sim;
}

/* A heat map of a uniformly stretched sheet (by 1 + e): interior nodes have
 * sigma_mean = 3 T L with T = K e, L = 1 + e (six bonds, sum of n n^T = 3 I),
 * the largest value, so the automatic range is exactly that and the centre
 * cell shows the map's red end; the PNG records the range. */
static void heatmap_written(void **state)
{
    (void)state;
    const char *sets[] = {"network.rows=9", "network.cols=10", "activity.phi=0.0",
                          "protocol=({time=0.01;})",
                          "outputs.heatmap=({file=\"s.png\"; at=0.0; scale=6;})"};
    const double e = 0.1;
    anet_sim *sim = stretched(sets, 5, e);
    char dir[512];
    run_ok(sim, "heat", dir, sizeof dir);
    anet_png_image img = {0};
    read_png(dir, "s.png", &img);
    assert_non_null(text_of(&img, "anet:range"));
    assert_close(atof(text_of(&img, "anet:range")), 3 * e * (1 + e), 1e-9);
    assert_true(img.width > 10 * 6 && img.height > 9 * 6);
    /* somewhere in the image, a red cell of the interior (the map's end) and
     * the lighter cells of the edge */
    int red = 0;
    for (int i = 0; i < img.width * img.height; i++)
        red += is_red_end(img.rgba + 4 * i);
    print_message("heat map %dx%d, %d pixels at the red end\n", img.width, img.height, red);
    assert_true(red >= (10 - 2) * (9 - 2) * 6 * 6); /* every interior cell */
    anet_png_image_free(&img);
    free_sim(sim);
}

/* The stretched sheet of heatmap_written, on the network: every triangle
 * whose three nodes are interior has sigma_mean = 3 e (1 + e) at its
 * corners, the automatic range, so it is the map's red end throughout; at
 * least 90% of their area (pixels, from the fit view's scale) is that red,
 * and the red end covers no more than the sheet and the colour bar. */
static void network_heatmap_written(void **state)
{
    (void)state;
    const int rows = 9, cols = 10, W = 400, H = 300;
    const double e = 0.1;
    const char *sets[] = {"network.rows=9", "network.cols=10", "activity.phi=0.0",
                          "protocol=({time=0.01;})",
                          "outputs.heatmap=({file=\"n.png\"; at=0.0; layout=\"network\"; "
                          "width=400; height=300; view=\"fit\"; margin=0.05;})"};
    anet_sim *sim = stretched(sets, 5, e);
    char dir[512];
    run_ok(sim, "heatnet", dir, sizeof dir);
    anet_png_image img = {0};
    read_png(dir, "n.png", &img);
    assert_non_null(text_of(&img, "anet:range"));
    assert_close(atof(text_of(&img, "anet:range")), 3 * e * (1 + e), 1e-9);
    assert_non_null(text_of(&img, "anet:renderer"));
    assert_true(img.width > W && img.height > H); /* the map, its colour bar and title */
    /* the fit view of the stretched sheet: box (1+e) [0, cols - 1/2] x [0, (rows-1) sqrt3/2] */
    double bw = (1 + e) * (cols - 0.5), bh = (1 + e) * (rows - 1) * sqrt(3.0) / 2;
    double pad = 0.05 * fmax(bw, bh);
    double scale = fmin(W / (bw + 2 * pad), H / (bh + 2 * pad));
    double tri = (1 + e) * (1 + e) * sqrt(3.0) / 4 * scale * scale;
    double interior = 2.0 * (rows - 3) * (cols - 3) * tri,
           all = 2.0 * (rows - 1) * (cols - 1) * tri;
    int red = 0;
    for (int i = 0; i < img.width * img.height; i++)
        red += is_red_end(img.rgba + 4 * i);
    print_message("network heat map %dx%d: %d red-end pixels (interior triangles %.0f, all %.0f)\n",
                  img.width, img.height, red, interior, all);
    /* the colour bar (16 px wide, as tall as the map) adds a little red end */
    assert_true(red >= 0.9 * interior);
    assert_true(red <= all + 0.25 * img.height * 16);
    anet_png_image_free(&img);
    free_sim(sim);
}

/* Snapshots coloured by stress: "stress" shades the triangles and draws no
 * links, "both" draws the links over them; without a colour bar the
 * stretched sheet (no negative value) has no blue pixel except the links.
 * The overlay writes its text at the top left (dark pixels there), and
 * nowhere else in an otherwise identical image. The images are 640 x 320
 * with a margin of 0.25, so that neither the text nor the colour bar
 * would cover the sheet (which would refit the view: docs/rendering.md
 * "Legend, scale bar and text") and all four have the same framing; the
 * legend and scale bar are off, and b.png's overlay is "" (a snapshot's
 * default is the movie's text). */
static void stress_snapshots_and_overlay(void **state)
{
    (void)state;
    enum { W = 640, H = 320 };
#define FRAME "width=640; height=320; margin=0.25; legend=false; scale_bar=false;"
    const char *sets[] = {
        "network.rows=9", "network.cols=10", "activity.phi=0.0", "protocol=({time=0.01;})",
        "outputs.snapshot=({file=\"s.png\"; at=0.0; " FRAME " color=\"stress\"; "
        "colorbar=false; overlay=\"\";},"
        " {file=\"b.png\"; at=0.0; " FRAME " color=\"both\"; colorbar=false; overlay=\"\";},"
        " {file=\"c.png\"; at=0.0; " FRAME " color=\"both\"; colorbar=true; overlay=\"\";},"
        " {file=\"t.png\"; at=0.0; " FRAME " color=\"both\"; colorbar=false; "
        "overlay=\"t = {t}, Rg = {rg}\";})"};
    anet_sim *sim = stretched(sets, 5, 0.1);
    char dir[512];
    run_ok(sim, "stress", dir, sizeof dir);
    anet_png_image s = {0}, b = {0}, c = {0}, t = {0};
    read_png(dir, "s.png", &s);
    read_png(dir, "b.png", &b);
    read_png(dir, "c.png", &c);
    read_png(dir, "t.png", &t);
    assert_int_equal(s.width, W);
    assert_int_equal(c.height, H);
    int n = W * H, red_s = 0, blue_s = 0, red_b = 0, blue_b = 0, blue_c = 0;
    for (int i = 0; i < n; i++) {
        red_s += is_red_end(s.rgba + 4 * i);
        red_b += is_red_end(b.rgba + 4 * i);
        blue_s += s.rgba[4 * i + 2] > s.rgba[4 * i] + 60;
        blue_b += b.rgba[4 * i + 2] > b.rgba[4 * i] + 60;
        blue_c += c.rgba[4 * i + 2] > c.rgba[4 * i] + 60;
    }
    print_message("stress: %d red-end, %d blue; both: %d red-end, %d blue; with bar %d blue\n",
                  red_s, blue_s, red_b, blue_b, blue_c);
    assert_true(red_s > 1000);
    assert_int_equal(blue_s, 0);
    assert_true(blue_b > 500);    /* the passive links */
    assert_true(red_b < red_s);   /* the links cover some of it */
    assert_true(blue_c > blue_b); /* the bar's blue half */
    assert_non_null(text_of(&s, "anet:range"));
    /* the overlay: dark text pixels in the top-left corner only */
    int dark_t = 0, dark_b = 0, differ_elsewhere = 0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            const unsigned char *p = t.rgba + 4 * (y * W + x), *q = b.rgba + 4 * (y * W + x);
            int corner = x < 300 && y < 12 + 40;
            if (corner) {
                dark_t += p[0] < 90 && p[1] < 90 && p[2] < 90;
                dark_b += q[0] < 90 && q[1] < 90 && q[2] < 90;
            } else
                differ_elsewhere += memcmp(p, q, 3) != 0;
        }
    print_message("overlay: %d dark pixels (%d without it), %d differ elsewhere\n", dark_t, dark_b,
                  differ_elsewhere);
    assert_true(dark_t > 40);
    assert_int_equal(dark_b, 0);
    assert_int_equal(differ_elsewhere, 0);
    anet_png_image_free(&s);
    anet_png_image_free(&b);
    anet_png_image_free(&c);
    anet_png_image_free(&t);
    free_sim(sim);
#undef FRAME
}

/* The camera: view = "sheet" stays on the undeformed sheet, so a sheet
 * shrunk to half its size covers half the height it does there; "fit"
 * follows it and fills the height up to the margin either way. The text,
 * legend and scale bar are turned off: the ink measured is the sheet's. */
static void ink_rows(const anet_png_image *img, int *top, int *bottom)
{
    *top = img->height;
    *bottom = -1;
    for (int y = 0; y < img->height; y++)
        for (int x = 0; x < img->width; x++) {
            const unsigned char *p = img->rgba + 4 * (y * img->width + x);
            if (p[0] < 200 || p[1] < 200 || p[2] < 200) {
                *top = y < *top ? y : *top;
                *bottom = y > *bottom ? y : *bottom;
            }
        }
}

static void camera_views(void **state)
{
    (void)state;
    const char *sets[] = {"network.rows=9", "network.cols=10", "activity.phi=0.0",
                          "protocol=({time=0.01;})",
                          "outputs.snapshot=({file=\"s.png\"; at=0.0; width=320; height=240;"
                          " view=\"sheet\"; margin=0.1; link_width=1.0; " NO_MARKS "},"
                          " {file=\"f.png\"; at=0.0; width=320; height=240; view=\"fit\";"
                          " margin=0.1; link_width=1.0; " NO_MARKS "})"};
    double heights[2][2];
    for (int k = 0; k < 2; k++) {
        double shrink = k == 0 ? 1.0 : 0.5;
        anet_sim *sim = stretched(sets, 5, shrink - 1.0);
        char dir[512];
        run_ok(sim, k == 0 ? "cam1" : "cam2", dir, sizeof dir);
        const char *files[] = {"s.png", "f.png"};
        for (int v = 0; v < 2; v++) {
            anet_png_image img = {0};
            read_png(dir, files[v], &img);
            int top, bottom;
            ink_rows(&img, &top, &bottom);
            heights[k][v] = bottom - top + 1;
            anet_png_image_free(&img);
        }
        free_sim(sim);
    }
    print_message("ink heights: sheet view %.0f -> %.0f px, fit view %.0f -> %.0f px\n",
                  heights[0][0], heights[1][0], heights[0][1], heights[1][1]);
    assert_close(heights[1][0] / heights[0][0], 0.5, 0.05);
    assert_close(heights[1][1] / heights[0][1], 1.0, 0.02);
    assert_close(heights[0][0], heights[0][1], 1.0);
}

/* A font that cannot be opened is a clear error naming the key, before the
 * run writes anything: no image, no resolved scene, no CSV. */
static void missing_font(void **state)
{
    (void)state;
    const char *sets[] = {"network.rows=4", "network.cols=4", "protocol=({time=0.5;})",
                          "outputs.observables={file=\"o.csv\"; every=0.1;}",
                          "outputs.snapshot=({file=\"x.png\"; overlay=\"t = {t}\";"
                          " font=\"/no/such/font.ttf\";})"};
    anet_sim *sim = make_sim(sets, 5);
    anet_error err;
    char dir[512], path[700];
    assert_int_equal(run_in(sim, "nofont", dir, sizeof dir, &err), ANET_EIO);
    print_message("%s\n", err.text);
    assert_non_null(strstr(err.text, "outputs.snapshot.[0].font"));
    assert_non_null(strstr(err.text, "/no/such/font.ttf"));
    assert_non_null(strstr(err.text, "cannot open"));
    const char *files[] = {"x.png", "o.csv", "resolved.scene"};
    for (int i = 0; i < 3; i++) {
        snprintf(path, sizeof path, "%s/%s", dir, files[i]);
        assert_int_equal(access(path, F_OK), -1);
    }
    assert_true(no_temporaries(dir));
    free_sim(sim);
}

/* The scene's colours: a black background and green passive links (the
 * text, legend and scale bar, in light grey on black, turned off). */
static void custom_colours(void **state)
{
    (void)state;
    const char *sets[] = {"network.rows=6", "network.cols=6", "activity.phi=0.0",
                          "protocol=({time=0.01;})",
                          "outputs.snapshot=({file=\"c.png\"; width=120; height=90;"
                          " background=\"#000000\"; passive_color=\"#00ff00\"; " NO_MARKS "})"};
    anet_sim *sim = make_sim(sets, 5);
    char dir[512];
    run_ok(sim, "colours", dir, sizeof dir);
    anet_png_image img = {0};
    read_png(dir, "c.png", &img);
    const unsigned char *p = img.rgba;
    assert_true(p[0] == 0 && p[1] == 0 && p[2] == 0 && p[3] == 255);
    int green = 0, other = 0;
    for (int i = 0; i < img.width * img.height; i++) {
        const unsigned char *q = img.rgba + 4 * i;
        green += q[1] == 255 && q[0] == 0 && q[2] == 0;
        other += q[0] != 0 || q[2] != 0; /* only black, green and their blends */
    }
    print_message("custom colours: %d pure green pixels, %d others\n", green, other);
    assert_true(green > 100);
    assert_int_equal(other, 0);
    anet_png_image_free(&img);
    free_sim(sim);
}

/* A movie's stress colours keep one scale: "auto" is the largest |f| of the
 * protocol times 1 b, not the frame's data. The stretched sheet's interior
 * (sigma_mean = 3 e (1 + e) = 0.33) at f = 1 shows the map's colour of 0.33
 * over [-1, 1], and with range = 0.33 the red end; decoded back within the
 * 4:2:0 conversion's tolerance (a uniform area). No text or scale bar
 * (which at 160 x 120 would refit the view away from the centre). */
static void movie_stress_range(void **state)
{
    (void)state;
    const double e = 0.1, sigma = 3 * e * (1 + e);
    const anet_colormap *cm = anet_colormap_lookup(NULL);
    for (int k = 0; k < 2; k++) {
        char movie[256];
        snprintf(movie, sizeof movie,
                 "outputs.movie={file=\"s.mp4\"; every=1.0; width=160; height=120; "
                 "color=\"stress\"; colorbar=false; overlay=\"\"; scale_bar=false; range=%s;}",
                 k == 0 ? "\"auto\"" : "0.33");
        const char *sets[] = {"network.rows=9",     "network.cols=10",         "activity.phi=0.0",
                              "activity.force=1.0", "protocol=({time=0.01;})", movie};
        decoded d;
        run_movie(stretched(sets, 6, e), k == 0 ? "mrange0" : "mrange1", "s.mp4", &d);
        assert_int_equal(d.frames, 1);
        unsigned char want[3];
        anet_colormap_symmetric_u8(cm, sigma, k == 0 ? 1.0 : 0.33, want);
        const unsigned char *c = d.first + 4 * (60 * 160 + 80);
        print_message("range %s: centre (%d, %d, %d), map (%d, %d, %d)\n", k ? "0.33" : "auto",
                      c[0], c[1], c[2], want[0], want[1], want[2]);
        for (int ch = 0; ch < 3; ch++)
            assert_true(abs(c[ch] - want[ch]) <= 6);
        free(d.first);
    }
}

/* The default tolerance on a real frame: the 50 x 50 sheet at 1280 x 720
 * (links about 15 pixels long), one link recoloured (passive -> active ON)
 * or moved across itself by 1 to 4 pixels: the recoloured link and the
 * moves of 2 pixels or more fail the default tolerance (more than 8
 * differing pixels), the 1-pixel move passes (docs/ci.md). */
static void one_link_against_the_tolerance(void **state)
{
    (void)state;
    const char *sets[] = {"network.rows=50", "network.cols=50", "activity.pattern=\"core\"",
                          "activity.phi=0.202", "protocol=({time=30.0;})"};
    anet_sim *sim = make_sim(sets, 5);
    anet_sim_advance(sim, 3000);
    const anet_lattice *lat = sim->lat;
    int n_nodes = lat->n_nodes, n = 0;
    int *a = malloc((size_t)lat->n_slots * sizeof *a),
        *b = malloc((size_t)lat->n_slots * sizeof *b);
    unsigned char *cat = calloc((size_t)lat->n_slots, 1);
    double *x = malloc((size_t)(n_nodes + 2) * sizeof *x),
           *y = malloc((size_t)(n_nodes + 2) * sizeof *y);
    assert_true(a && b && cat && x && y);
    for (int sl = 0; sl < lat->n_slots; sl++)
        if (lat->slot_kept[sl]) {
            a[n] = lat->slot_a[sl];
            b[n] = lat->slot_b[sl];
            cat[n++] = sim->slot_active[sl] ? ANET_LINK_ACTIVE_ON : ANET_LINK_PASSIVE;
        }
    memcpy(x, sim->x, (size_t)n_nodes * sizeof *x);
    memcpy(y, sim->y, (size_t)n_nodes * sizeof *y);
    anet_render_desc rd = {0};
    rd.width = 1280;
    rd.height = 720;
    rd.view[0] = -3.0;
    rd.view[1] = 53.0;
    rd.view[2] = -3.0;
    rd.view[3] = 46.0;                         /* 720 / 49 pixels per b */
    static const anet_scene_picture no_colors; /* the scene's default colours */
    anet_images_colors(&no_colors, &rd);
    anet_error err;
    anet_error_reset(&err);
    anet_renderer *r = anet_renderer_alloc(&rd, &err);
    assert_non_null(r);
    unsigned char *i0 = malloc(1280 * 720 * 4), *i1 = malloc(1280 * 720 * 4);
    assert_true(i0 && i1);
    anet_draw_list dl = {0};
    dl.n_nodes = n_nodes;
    dl.x = x;
    dl.y = y;
    dl.n_links = n;
    dl.a = a;
    dl.b = b;
    dl.category = cat;
    assert_int_equal(anet_renderer_draw(r, &dl, i0, &err), ANET_OK);
    const anet_tolerance tol = anet_tolerance_defaults();
    anet_compare_result res;
    const int l = 100; /* a passive link of the bottom rows */
    assert_int_equal(cat[l], ANET_LINK_PASSIVE);
    cat[l] = ANET_LINK_ACTIVE_ON;
    assert_int_equal(anet_renderer_draw(r, &dl, i1, &err), ANET_OK);
    cat[l] = ANET_LINK_PASSIVE;
    assert_int_equal(anet_compare_images(i0, i1, 1280, 720, &tol.cmp, &res, NULL, &err), ANET_OK);
    print_message("one link recoloured: %ld differing pixels, %ld anti-aliasing\n", res.n_diff,
                  res.n_aa);
    assert_true(res.n_diff > tol.max_diff_pixels);
    /* link l drawn between two extra nodes, moved perpendicular to itself */
    double dx = x[b[l]] - x[a[l]], dy = y[b[l]] - y[a[l]], len = sqrt(dx * dx + dy * dy);
    int a0 = a[l], b0 = b[l];
    for (int px = 1; px <= 4; px++) {
        double s = px * 49.0 / 720.0; /* px pixels in b */
        x[n_nodes] = x[a0] - s * dy / len;
        y[n_nodes] = y[a0] + s * dx / len;
        x[n_nodes + 1] = x[b0] - s * dy / len;
        y[n_nodes + 1] = y[b0] + s * dx / len;
        a[l] = n_nodes;
        b[l] = n_nodes + 1;
        dl.n_nodes = n_nodes + 2;
        assert_int_equal(anet_renderer_draw(r, &dl, i1, &err), ANET_OK);
        a[l] = a0;
        b[l] = b0;
        assert_int_equal(anet_compare_images(i0, i1, 1280, 720, &tol.cmp, &res, NULL, &err),
                         ANET_OK);
        print_message("one link moved %d px: %ld differing pixels, %ld anti-aliasing\n", px,
                      res.n_diff, res.n_aa);
        if (px == 1)
            assert_true(res.n_diff <= tol.max_diff_pixels);
        else
            assert_true(res.n_diff > tol.max_diff_pixels);
    }
    free(i0);
    free(i1);
    free(a);
    free(b);
    free(cat);
    free(x);
    free(y);
    anet_renderer_free(r);
    free_sim(sim);
}

/* ---- pictures that explain themselves (docs/scenes.md "Legend and scale
 * bar", docs/rendering.md "Colours", "Axes") ---- */

/* The documented colours: the links' defaults and the marks' ink. */
static const unsigned char passive_rgb[3] = {0x1f, 0x59, 0xd9}, on_rgb[3] = {0xd9, 0x1a, 0x1a},
                           off_rgb[3] = {0xf2, 0xa6, 0xa6}, ink_rgb[3] = {34, 34, 34},
                           white_rgb[3] = {255, 255, 255};

static int pixel_is(const anet_png_image *img, int x, int y, const unsigned char c[3])
{
    const unsigned char *p = img->rgba + 4 * ((size_t)y * img->width + x);
    return p[0] == c[0] && p[1] == c[1] && p[2] == c[2];
}

/* Pixels of the rectangle [x0, x1) x [y0, y1) that are exactly c. */
static int count_exact(const anet_png_image *img, int x0, int y0, int x1, int y1,
                       const unsigned char c[3])
{
    int n = 0;
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++)
            n += pixel_is(img, x, y, c);
    return n;
}

/* Dark grey pixels (every channel below 100: text and marks, not the
 * links' blue or red) of the rectangle [x0, x1) x [y0, y1). */
static int count_dark(const unsigned char *rgba, int w, int x0, int y0, int x1, int y1)
{
    int n = 0;
    for (int y = y0; y < y1; y++)
        for (int x = x0; x < x1; x++) {
            const unsigned char *p = rgba + 4 * ((size_t)y * w + x);
            n += p[0] < 100 && p[1] < 100 && p[2] < 100;
        }
    return n;
}

/* The font's line (ascender + descender) at size pixels: the legend's rows. */
static int font_line(int size)
{
    anet_error err;
    anet_error_reset(&err);
    anet_text *t = anet_text_alloc(ANET_SCENE_DEFAULT_FONT, size, &err);
    assert_non_null(t);
    int asc, desc;
    anet_text_line(t, &asc, &desc);
    anet_text_free(t);
    return asc + desc;
}

/* Pixels per b of a w x h image of the undeformed rows x cols sheet with
 * view = "sheet" and margin m, from the lattice's geometry (docs/model.md:
 * x = i + (j mod 2)/2, y = j sqrt(3)/2) and the view rule (docs/rendering.md
 * "View"; docs/scenes.md: the margin a fraction of the larger side). */
static double sheet_scale(int rows, int cols, int w, int h, double m)
{
    double bw = cols - 1 + (rows > 1 ? 0.5 : 0.0), bh = (rows - 1) * sqrt(3.0) / 2;
    double pad = m * fmax(fmax(bw, bh), 1.0);
    return fmin(w / (bw + 2 * pad), h / (bh + 2 * pad));
}

/* The legend at its documented place: an entry a line of the font from
 * 12 pixels above the bottom, each swatch 1.5 em x max(2, em / 5) pixels,
 * 16 from the left, centred on its line, in the documented colours
 * (passive #1f59d9, active ON #d91a1a, active OFF #f2a6a6), exactly; the
 * scale bar's L = 2 b (the largest 1, 2, 5 x 10^k b of at most a fifth of
 * the width: 256 px at 67.4 px/b) as 135 ink pixels ending 16 from the
 * right, 12 above the bottom; the overlay text at the top left. With
 * legend = false, scale_bar = false and overlay = "" the same image has
 * none of them, and the two differ nowhere else. A stress-only picture has
 * no legend; a sheet without active links names only "passive". */
static void legend_scale_bar_and_overlay(void **state)
{
    (void)state;
    const int W = 1280, H = 720, em = 20;
    const char *sets[] = {"network.rows=12", "network.cols=12", "protocol=({time=2.0;})",
                          "outputs={snapshot=({file=\"a.png\";},"
                          " {file=\"n.png\"; legend=false; scale_bar=false; overlay=\"\";},"
                          " {file=\"s.png\"; color=\"stress\"; colorbar=false;});}"};
    char dir[512];
    run_once(make_sim(sets, 4), "marks", dir, sizeof dir);
    anet_png_image a = {0}, n = {0}, st = {0};
    read_png(dir, "a.png", &a);
    read_png(dir, "n.png", &n);
    read_png(dir, "s.png", &st);
    assert_int_equal(a.width, W);
    assert_int_equal(a.height, H);

    int line = font_line(em), th = 4, sw = 30;
    int y0 = H - 12 - 3 * line;
    const unsigned char *colour[3] = {passive_rgb, on_rgb, off_rgb};
    for (int k = 0; k < 3; k++) {
        int top = y0 + k * line + (line - th) / 2;
        int got = count_exact(&a, 16, top, 16 + sw, top + th, colour[k]);
        print_message(
            "legend entry %d: %d of %d swatch pixels (%d, %d, %d) at x 16..%d, y %d..%d\n", k, got,
            sw * th, colour[k][0], colour[k][1], colour[k][2], 16 + sw - 1, top, top + th - 1);
        assert_int_equal(got, sw * th);
        /* its edges: background just outside */
        assert_true(pixel_is(&a, 16 + sw / 2, top - 1, white_rgb));
        assert_true(pixel_is(&a, 16 + sw / 2, top + th, white_rgb));
        assert_true(pixel_is(&a, 15, top + 1, white_rgb));
        assert_true(pixel_is(&a, 16 + sw, top + 1, white_rgb));
        /* nothing there without the legend, nor on a picture without links */
        assert_int_equal(count_exact(&n, 16, top, 16 + sw, top + th, white_rgb), sw * th);
        assert_int_equal(count_exact(&st, 16, top, 16 + sw, top + th, white_rgb), sw * th);
    }
    /* the labels: dark text right of the swatches */
    int label_ink = count_dark(a.rgba, W, 16 + sw, y0, 16 + sw + 200, H - 12);
    print_message("legend labels: %d dark pixels\n", label_ink);
    assert_true(label_ink > 300);
    assert_int_equal(count_dark(n.rgba, W, 0, y0, 300, H), 0);

    double s = sheet_scale(12, 12, W, H, 0.05);
    int len = (int)lround(2.0 * s); /* 2 b: 5 b = 337 px > 256, 2 b = 135 px */
    assert_true(5 * s > W / 5.0 && 2 * s <= W / 5.0);
    int bx = W - 16 - len, by = H - 12 - th;
    int bar = count_exact(&a, bx, by, W - 16, H - 12, ink_rgb);
    print_message("scale bar at %.2f px/b: %d of %d ink pixels at x %d..%d, y %d..%d\n", s, bar,
                  len * th, bx, W - 17, by, H - 13);
    assert_int_equal(bar, len * th);
    assert_true(pixel_is(&a, bx - 1, by + 1, white_rgb));
    assert_true(pixel_is(&a, W - 16, by + 1, white_rgb));
    assert_true(pixel_is(&a, bx + len / 2, H - 12, white_rgb));
    /* its label "2 b" above it */
    int bar_label = count_dark(a.rgba, W, bx, by - 4 - line, W - 16, by - 4);
    print_message("scale bar label: %d dark pixels\n", bar_label);
    assert_true(bar_label > 40);
    assert_int_equal(count_dark(n.rgba, W, W - 300, H - 80, W, H), 0);

    /* the overlay, top left */
    int text = count_dark(a.rgba, W, 16, 12, 600, 12 + line);
    print_message("overlay: %d dark pixels\n", text);
    assert_true(text > 200);
    assert_int_equal(count_dark(n.rgba, W, 0, 0, W, 12 + line + 4), 0);
    /* and the three differ from the bare image only in their corners */
    int elsewhere = 0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            int overlay = x < 600 && y < 12 + line + 2;
            int legend = x < 300 && y >= y0 - 1;
            int scale = x >= bx - 40 && y >= by - 8 - line;
            if (!overlay && !legend && !scale)
                elsewhere += memcmp(a.rgba + 4 * ((size_t)y * W + x),
                                    n.rgba + 4 * ((size_t)y * W + x), 3) != 0;
        }
    assert_int_equal(elsewhere, 0);
    anet_png_image_free(&a);
    anet_png_image_free(&n);
    anet_png_image_free(&st);

    /* no active links: one entry, "passive", on the bottom line */
    const char *passive[] = {"network.rows=12", "network.cols=12", "activity.phi=0.0",
                             "protocol=({time=0.5;})", "outputs={snapshot=({file=\"p.png\";});}"};
    run_once(make_sim(passive, 5), "marks_passive", dir, sizeof dir);
    anet_png_image p = {0};
    read_png(dir, "p.png", &p);
    int top = H - 12 - line + (line - th) / 2;
    assert_int_equal(count_exact(&p, 16, top, 16 + sw, top + th, passive_rgb), sw * th);
    assert_int_equal(count_exact(&p, 0, H - 12 - 3 * line, 300, H, on_rgb), 0);
    assert_int_equal(count_exact(&p, 0, H - 12 - 3 * line, 300, H, off_rgb), 0);
    anet_png_image_free(&p);
}

/* The scale bar's length in b by its documented rule: the largest 1, 2
 * or 5 times a power of ten whose bar, at s px/b, is at most w / 5. */
static double bar_length_b(double s, int w)
{
    double best = 0.0;
    for (int e = -6; e <= 6; e++)
        for (int m = 1; m <= 5; m += m == 2 ? 3 : 1) {
            double l = m * pow(10.0, e);
            if (l * s <= w / 5.0 + 1e-9 && l > best)
                best = l;
        }
    return best;
}

/* The movie: its frames carry the legend, and the scale bar where the
 * view is fixed (view = "sheet": 5 b = 57 px at 11.4 px/b on 320 x 240
 * with a margin of 0.5, which leaves the marks room beside the sheet), not
 * with view = "fit", whose scale changes from frame to frame. Read back
 * through H.264: dark grey stays dark. */
static void movie_scale_bar_only_fixed_view(void **state)
{
    (void)state;
    const int W = 320, H = 240;
    int dark[2] = {0, 0}, legend[2] = {0, 0};
#define MOVIE_OF(view)                                                                             \
    "outputs={movie={file=\"m.mp4\"; every=1.0; width=320; height=240; font_size=12; "             \
    "margin=0.5; view=\"" view "\";};}"
    static const char *const movies[2] = {MOVIE_OF("sheet"), MOVIE_OF("fit")};
#undef MOVIE_OF
    for (int k = 0; k < 2; k++) {
        const char *sets[] = {"network.rows=12", "network.cols=12", "protocol=({time=1.0;})",
                              movies[k]};
        decoded d;
        run_movie(make_sim(sets, 4), k == 0 ? "movie_sheet" : "movie_fit", "m.mp4", &d);
        double s = sheet_scale(12, 12, W, H, 0.5);
        int len = (int)lround(bar_length_b(s, W) * s), th = 2; /* max(2, round(12 / 5)) */
        assert_true(bar_length_b(s, W) == 5.0);
        dark[k] = count_dark(d.first, W, W - 16 - len, H - 12 - th, W - 16, H - 12);
        /* the legend's red swatch (active ON), 18 x 2 pixels at x = 16 */
        int line = font_line(12), top = H - 12 - 2 * line + (line - th) / 2;
        for (int y = top; y < top + th; y++)
            for (int x = 16; x < 16 + 18; x++)
                legend[k] += is_red_end(d.first + 4 * ((size_t)y * W + x)) ||
                             (d.first[4 * ((size_t)y * W + x)] > 150 &&
                              d.first[4 * ((size_t)y * W + x) + 2] < 100);
        print_message("movie view %s: %d dark scale-bar pixels of %d, %d red legend pixels\n",
                      k == 0 ? "sheet" : "fit", dark[k], len * th, legend[k]);
        free(d.first);
    }
    assert_true(dark[0] >= 0.9 * 57 * 2);
    assert_int_equal(dark[1], 0);
    assert_true(legend[0] >= 18 && legend[1] >= 18);
}

/* On an image too small for the marks beside the sheet (12 x 12 at
 * 320 x 240 with the default 20-pixel text), they do not cover it: the
 * view is fitted between the band the text takes at the top (its box, 12
 * + a line, and 4 pixels) and the band the legend takes at the bottom (3
 * lines from 12 above the bottom, and 4 pixels), docs/rendering.md "Legend,
 * scale bar and text". No link pixel lies in either band but the legend's
 * swatches, the sheet is drawn between them, and the scale bar measures
 * the scale of that fit: s = min(320 / 12.65, (240 - 40 - 88) / 10.68) =
 * 10.5 px/b, 5 b = 52 px. */
static void marks_never_cover_the_sheet(void **state)
{
    (void)state;
    const int W = 320, H = 240;
    const char *sets[] = {"network.rows=12", "network.cols=12", "protocol=({time=2.0;})",
                          "outputs={snapshot=({file=\"small.png\"; width=320; height=240;});}"};
    char dir[512];
    run_once(make_sim(sets, 4), "cover", dir, sizeof dir);
    anet_png_image img = {0};
    read_png(dir, "small.png", &img);
    int line = font_line(20), top = 12 + line + 4, bottom = 12 + 3 * line + 4;
    int in_top = 0, in_bottom = 0, sheet = 0;
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            const unsigned char *q = img.rgba + 4 * ((size_t)y * W + x);
            /* a link's pixel: blue or red over white, any coverage */
            int link = q[2] > q[0] + 30 || (q[0] > q[2] + 30 && q[0] > q[1] + 30);
            int swatch = x >= 16 && x < 46 && y >= H - 12 - 3 * line;
            if (y < top)
                in_top += link;
            else if (y >= H - bottom)
                in_bottom += link && !swatch;
            else
                sheet += link;
        }
    double vw = 11.5 + 2 * 0.575, vh = 11 * sqrt(3.0) / 2 + 2 * 0.575;
    double s = fmin(W / vw, (H - top - bottom) / vh);
    int len = (int)lround(bar_length_b(s, W) * s);
    int bar = count_exact(&img, W - 16 - len, H - 16, W - 16, H - 12, ink_rgb);
    print_message("small image: %d link pixels in the top band, %d in the bottom band, %d "
                  "between; scale %.2f px/b, bar %g b = %d px: %d of %d ink pixels\n",
                  in_top, in_bottom, sheet, s, bar_length_b(s, W), len, bar, 4 * len);
    assert_int_equal(in_top, 0);
    assert_int_equal(in_bottom, 0);
    assert_true(sheet > 1000);
    assert_true(bar_length_b(s, W) == 5.0);
    assert_int_equal(bar, 4 * len);
    assert_true(pixel_is(&img, W - 16 - len - 1, H - 14, white_rgb));
    anet_png_image_free(&img);
}

/* The first and last column (columns = 1) or row of img with more than 40
 * pixels of the map's red end. */
static void red_span(const anet_png_image *img, int columns, int *first, int *last)
{
    int n_lines = columns ? img->width : img->height, n_along = columns ? img->height : img->width;
    *first = n_lines;
    *last = -1;
    for (int a = 0; a < n_lines; a++) {
        int n = 0;
        for (int b = 0; b < n_along; b++) {
            int x = columns ? a : b, y = columns ? b : a;
            n += is_red_end(img->rgba + 4 * ((size_t)y * img->width + x));
        }
        if (n > 40) {
            *first = a < *first ? a : *first;
            *last = a;
        }
    }
}

/* The lattice heat map of a small sheet at the documented "auto" scale,
 * ceil(400 / max(rows, cols)) pixels a cell (at least 8): 34 for 12 x 12,
 * so the stretched sheet's 10 x 10 interior cells (the map's red end) are
 * 340 x 340 pixels; scale = 8 set by the user is kept (80 x 80). Its axes:
 * tick marks (4 px of ink below and left of the frame) at the centres of
 * the labelled cells, every 2nd at 34 px a cell (labels at least 2.5 em =
 * 35 px apart), labels under and beside them; axes = false draws none. */
static void heatmap_scale_and_axes(void **state)
{
    (void)state;
    const char *sets[] = {"network.rows=12", "network.cols=12", "activity.phi=0.0",
                          "protocol=({time=0.01;})",
                          "outputs={heatmap=({file=\"auto.png\"; at=0.0;},"
                          " {file=\"eight.png\"; at=0.0; scale=8;},"
                          " {file=\"bare.png\"; at=0.0; axes=false;});}"};
    char dir[512];
    run_once(stretched(sets, 5, 0.1), "heat_axes", dir, sizeof dir);
    const char *files[3] = {"auto.png", "eight.png", "bare.png"};
    const int cell[3] = {34, 8, 34};
    for (int f = 0; f < 3; f++) {
        anet_png_image img = {0};
        read_png(dir, files[f], &img);
        /* the red end's box: the columns and rows with more red-end pixels
         * than the colour bar's strip (16 wide, a few rows at its top) has */
        int x0, x1, y0, y1;
        red_span(&img, 1, &x0, &x1);
        red_span(&img, 0, &y0, &y1);
        int s = cell[f];
        print_message("%s: %d x %d image, interior %d x %d px (10 cells of %d)\n", files[f],
                      img.width, img.height, x1 - x0 + 1, y1 - y0 + 1, s);
        assert_int_equal(x1 - x0 + 1, 10 * s);
        assert_int_equal(y1 - y0 + 1, 10 * s);
        int mx = x0 - s, my = y0 - s, mh = 12 * s; /* the map: one edge cell around */
        int below = my + mh + 1;                   /* the first row under the frame */
        if (f == 0) {
            assert_true(img.width > 12 * s && img.height > 12 * s);
            for (int i = 0; i < 12; i++) {
                int x = mx + i * s + s / 2, want = i % 2 == 0;
                int tick = 1;
                for (int r = 0; r < 4; r++)
                    tick &= pixel_is(&img, x, below + r, ink_rgb);
                assert_int_equal(tick, want);
            }
            for (int j = 0; j < 12; j++) {
                int y = my + (11 - j) * s + s / 2, want = j % 2 == 0;
                int tick = 1;
                for (int c = 0; c < 4; c++)
                    tick &= pixel_is(&img, mx - 2 - c, y, ink_rgb);
                assert_int_equal(tick, want);
            }
            /* the labels beyond the ticks: one group of dark pixels per
             * labelled cell (0, 2, ..., 10), groups 8 px apart or more;
             * left of the map also the axis name "j", at the map's middle
             * (between the labels 4 and 6), "i" is under the labels' line */
            int line = font_line(14), groups_i = 0, groups_j = 0, last = -100;
            for (int x = 0; x < img.width; x++)
                if (count_dark(img.rgba, img.width, x, below + 4, x + 1, below + 4 + 3 + line)) {
                    groups_i += x - last >= 8;
                    last = x;
                }
            last = -100;
            for (int y = my; y < my + mh; y++)
                if (count_dark(img.rgba, img.width, mx - 6 - 3 - 40, y, mx - 6, y + 1)) {
                    groups_j += y - last >= 8;
                    last = y;
                }
            int under = count_dark(img.rgba, img.width, mx, below + 4, mx + 12 * s, img.height);
            int left = count_dark(img.rgba, img.width, 0, my, mx - 6, my + mh);
            print_message("axes: %d label groups under the map, %d left of it; %d and %d dark "
                          "pixels with the names i, j\n",
                          groups_i, groups_j, under, left);
            assert_int_equal(groups_i, 6);
            assert_int_equal(groups_j, 6 + 1);
            assert_true(under > 60 && left > 60);
        }
        if (f == 2) { /* no axes: nothing below the frame or left of it */
            assert_int_equal(count_dark(img.rgba, img.width, 0, below, mx + 12 * s, img.height), 0);
            assert_int_equal(count_dark(img.rgba, img.width, 0, my, mx - 1, my + mh), 0);
        }
        anet_png_image_free(&img);
    }
}

/* The colour maps a scene names are the renderer's: viridis's end
 * (#fde725, matplotlib's viridis at 1) fills the stretched sheet's
 * interior, at its largest |sigma_mean|, on the network and on the lattice;
 * "blue-white-red" draws exactly what "coolwarm" draws. */
static void scene_colormaps(void **state)
{
    (void)state;
    static const unsigned char viridis_end[3] = {0xfd, 0xe7, 0x25};
    const char *sets[] = {
        "network.rows=9", "network.cols=10", "activity.phi=0.0", "protocol=({time=0.01;})",
        "outputs={snapshot=({file=\"v.png\"; at=0.0; width=320; height=240; color=\"stress\";"
        " colormap=\"viridis\";},"
        " {file=\"c.png\"; at=0.0; width=320; height=240; color=\"both\"; colormap=\"coolwarm\";},"
        " {file=\"b.png\"; at=0.0; width=320; height=240; color=\"both\";"
        " colormap=\"blue-white-red\";});"
        " heatmap=({file=\"h.png\"; at=0.0; colormap=\"viridis\";}); }"};
    char dir[512];
    run_once(stretched(sets, 5, 0.1), "colormaps", dir, sizeof dir);
    anet_png_image v = {0}, c = {0}, b = {0}, h = {0};
    read_png(dir, "v.png", &v);
    read_png(dir, "c.png", &c);
    read_png(dir, "b.png", &b);
    read_png(dir, "h.png", &h);
    int on_net = count_exact(&v, 0, 0, v.width, v.height, viridis_end);
    int on_lattice = count_exact(&h, 0, 0, h.width, h.height, viridis_end);
    print_message("viridis end: %d pixels on the network, %d on the lattice (cells %d)\n", on_net,
                  on_lattice, 8 * 7 * 40 * 40);
    assert_true(on_net > 3000);
    /* 8 x 7 interior cells of ceil(400 / 10) = 40 px, and the bar's top rows */
    assert_true(on_lattice >= 8 * 7 * 40 * 40);
    assert_int_equal(count_exact(&c, 0, 0, c.width, c.height, viridis_end), 0);
    assert_int_equal(memcmp(c.rgba, b.rgba, (size_t)c.width * c.height * 4), 0);
    anet_png_image_free(&v);
    anet_png_image_free(&c);
    anet_png_image_free(&b);
    anet_png_image_free(&h);
}

/* The PNG at dir/file, read (freed by the caller), with its size checked. */
static anet_png_image read_sized(const char *dir, const char *file, int w, int h)
{
    char path[600];
    snprintf(path, sizeof path, "%s/%s", dir, file);
    anet_error err;
    anet_error_reset(&err);
    anet_png_image img = {0};
    if (anet_png_read(path, &img, &err) != ANET_OK)
        fail_msg("%s: %s", path, err.text);
    assert_int_equal(img.width, w);
    assert_int_equal(img.height, h);
    return img;
}

/* The fractions of an image's pixels that are blue (b > r + 60: passive
 * links) and red (r > b + 60: active ones), as snapshots_written counts. */
static void blue_red(const anet_png_image *img, double *blue, double *red)
{
    long nb = 0, nr = 0, n = (long)img->width * img->height;
    for (long i = 0; i < n; i++) {
        const unsigned char *q = img->rgba + 4 * i;
        nb += q[2] > q[0] + 60;
        nr += q[0] > q[2] + 60;
    }
    *blue = (double)nb / n;
    *red = (double)nr / n;
}

/* The links' level of detail (docs/rendering.md): "auto" draws the links
 * of the study's 50 x 50 sheet at 1280 x 720 (15.2 pixels per b) and the
 * triangles where the view has at most anet_lod_threshold (1.73 at the
 * default width) pixels per b; and the triangles look like the links from
 * a distance. A 120 x 120 sheet of Mov1's physics, its core pulling for
 * 20 time units, at 320 x 172 (1.50 pixels per b: the links cover the flat
 * sheet solidly) drawn both ways: the mean colours of a 16 x 16 grid of
 * blocks (20 x 10.75 pixels each) must agree within TOL_BLOCK and on
 * average within TOL_BLOCK_MEAN, the blue and red pixels' shares within
 * TOL_SHARE of each other. Where those come from:
 *   - the outline: the links reach w/2 + 1/2 = 1.5 pixels beyond the
 *     sheet's outer nodes, the triangles end at them and their edge pixel
 *     is half covered (4 samples): a band of up to 2 pixels. A block
 *     crossed by the outline along its 20-pixel side has up to 2 x 20 = 40
 *     of its 215 pixels (19%) blue in one and white in the other, 0.19 x
 *     (255 - 31) = 42 of red's difference: TOL_BLOCK = 42;
 *   - ON and OFF: each pixel of the links shows the last link drawn over
 *     it, the triangles their links' mean; ON and OFF differ by 140 in green
 *     and blue, so a block's links' mean wanders from the triangles' by
 *     about 140 / 2 / sqrt(N), N ~ 215 / 3 independent pixels (a link
 *     covers about 3): 8 in the ~20 blocks of the core; with the ~40
 *     blocks the outline crosses (~15 each) that is (20 x 8 + 40 x 15) /
 *     256 = 3 on average over the 256 blocks: TOL_BLOCK_MEAN = 6 (measured:
 *     25.5 at most, on the outline, and 4.2 on average; shares 3.2% and 3.4%
 *     apart);
 *   - the shares: the outline's band of up to 2 pixels around a sheet of
 *     about 190 x 160 pixels is 2 x 2 x 350 / 30400 = 4.6% of the blue:
 *     TOL_SHARE = 0.05 (relative).
 * At 160 x 86 (0.75 pixels per b, as the 1000 x 1000 sheet at 1280 x
 * 720) the level of detail draws the coarse mesh of every second node
 * (render/lod.h, anet_lod_step): compared in blocks of the same size, 8 x
 * 8, with the tolerances below. The core has not folded at t = 20, so no
 * block differs by the darkening of overlaps (the folded sheet's numbers
 * are in docs/rendering.md). */
#define TOL_BLOCK          42.0
#define TOL_BLOCK_MEAN     6.0
#define TOL_SHARE          0.05
#define TOL_BLOCK_MEAN_FAR 12.0
#define TOL_SHARE_FAR      0.10

/* The links' drawing l against the triangles' f of the same state, in a
 * grid of bw x bh blocks: every block's mean colour within TOL_BLOCK, their
 * mean within tol_mean, and the blue and red shares within tol_share of
 * the links'. */
static void compare_lod(const anet_png_image *l, const anet_png_image *f, int bw, int bh,
                        double tol_mean, double tol_share)
{
    anet_error err;
    anet_error_reset(&err);
    anet_compare_blocks_result br;
    assert_int_equal(anet_compare_blocks(l->rgba, f->rgba, l->width, l->height, bw, bh, &br, &err),
                     ANET_OK);
    double lb, lr, fb, fr;
    blue_red(l, &lb, &lr);
    blue_red(f, &fb, &fr);
    print_message("lod at %d x %d: blocks differ by at most %.1f (block %d, %d), %.2f on "
                  "average; blue %.4f / %.4f, red %.4f / %.4f (links / faces)\n",
                  l->width, l->height, br.max, br.worst_i, br.worst_j, br.mean, lb, fb, lr, fr);
    assert_true(br.max <= TOL_BLOCK);
    assert_true(br.mean <= tol_mean);
    assert_true(fabs(fb - lb) <= tol_share * lb);
    assert_true(fabs(fr - lr) <= tol_share * lr);
}

static void lod_faces_look_like_links(void **state)
{
    (void)state;
    /* the study's sheet at the default 1280 x 720: auto draws the links */
    const char *small[] = {"protocol=({time=0.1;})",
                           "outputs={snapshot=({file=\"study.png\"; " NO_MARKS "});}"};
    anet_sim *sim = make_sim(small, 2);
    anet_error err;
    anet_error_reset(&err);
    char dir[512];
    snprintf(dir, sizeof dir, "%s/lod50", root);
    anet_run_desc desc = {dir, "test", NULL, NULL, NULL, 0, 0, NULL, NULL};
    assert_int_equal(anet_run_scene(sim->scene, sim, &desc, &err), ANET_OK);
    anet_png_image study = read_sized(dir, "study.png", 1280, 720);
    assert_non_null(text_of(&study, "anet:lod"));
    assert_string_equal(text_of(&study, "anet:lod"), "links");
    anet_png_image_free(&study);
    free_sim(sim);

    const char *sets[] = {
        "network.rows=120", "network.cols=120", "protocol=({time=20.0;})",
        "outputs={snapshot=("
        "{file=\"links.png\"; width=320; height=172; lod=\"links\"; " NO_MARKS "},"
        "{file=\"faces.png\"; width=320; height=172; lod=\"faces\"; " NO_MARKS "},"
        "{file=\"auto.png\"; width=320; height=172; " NO_MARKS "},"
        "{file=\"near.png\"; width=640; height=360; " NO_MARKS "},"
        "{file=\"far_links.png\"; width=160; height=86; lod=\"links\"; " NO_MARKS "},"
        "{file=\"far_faces.png\"; width=160; height=86; lod=\"faces\"; " NO_MARKS "});}"};
    sim = make_sim(sets, 4);
    anet_error_reset(&err);
    snprintf(dir, sizeof dir, "%s/lod120", root);
    desc.outdir = dir;
    assert_int_equal(anet_run_scene(sim->scene, sim, &desc, &err), ANET_OK);
    anet_png_image links = read_sized(dir, "links.png", 320, 172);
    anet_png_image faces = read_sized(dir, "faces.png", 320, 172);
    anet_png_image aut = read_sized(dir, "auto.png", 320, 172);
    anet_png_image near = read_sized(dir, "near.png", 640, 360);
    /* auto: faces at 1.50 pixels per b, links at 3.13 */
    assert_string_equal(text_of(&links, "anet:lod"), "links");
    assert_string_equal(text_of(&faces, "anet:lod"), "faces");
    assert_string_equal(text_of(&aut, "anet:lod"), "faces");
    assert_string_equal(text_of(&near, "anet:lod"), "links");
    assert_memory_equal(aut.rgba, faces.rgba, (size_t)320 * 172 * 4);

    compare_lod(&links, &faces, 16, 16, TOL_BLOCK_MEAN, TOL_SHARE);
    double lb, lr;
    blue_red(&links, &lb, &lr);
    assert_true(lr > 0.02 && lb > 0.3); /* the core red, the rest blue */
    /* at 160 x 86 (0.75 pixels per b) the triangles of every second node */
    anet_png_image far_l = read_sized(dir, "far_links.png", 160, 86);
    anet_png_image far_f = read_sized(dir, "far_faces.png", 160, 86);
    /* the same blocks of 20 x 10.75 pixels (8 x 8 of them): the same
     * TOL_BLOCK; but about 24 of the 64 cross the outline, (24 x 20 + a
     * few in the core) / 64 = 8 on average: TOL_BLOCK_MEAN_FAR = 12; and the
     * band of 2 pixels around a sheet of about 95 x 80 pixels is 2 x 2 x
     * 175 / 7600 = 9.2% of the blue: TOL_SHARE_FAR = 0.10 (measured: 33.4,
     * 9.8, 6.5% and 5.1%) */
    compare_lod(&far_l, &far_f, 8, 8, TOL_BLOCK_MEAN_FAR, TOL_SHARE_FAR);
    anet_png_image_free(&far_l);
    anet_png_image_free(&far_f);
    anet_png_image_free(&links);
    anet_png_image_free(&faces);
    anet_png_image_free(&aut);
    anet_png_image_free(&near);
    free_sim(sim);

    /* the rule itself, at the scales of the 50 x 50 and the 1000 x 1000
     * sheets at 1280 x 720 (0.746 pixels per b) */
    anet_scene_picture pic = {0};
    pic.link_width = 2.0;
    pic.lod = ANET_LOD_AUTO;
    assert_false(anet_images_lod_faces(&pic, 15.2));
    assert_true(anet_images_lod_faces(&pic, 0.746));
    assert_true(anet_images_lod_faces(&pic, 1.73));
    assert_false(anet_images_lod_faces(&pic, 1.74));
    pic.link_width = 4.0; /* threshold 2 */
    assert_true(anet_images_lod_faces(&pic, 2.0));
    assert_false(anet_images_lod_faces(&pic, 2.01));
    pic.lod = ANET_LOD_LINKS;
    assert_false(anet_images_lod_faces(&pic, 0.1));
    pic.lod = ANET_LOD_FACES;
    assert_true(anet_images_lod_faces(&pic, 100.0));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(snapshots_written),
        cmocka_unit_test(run_snapshot_colours),
        cmocka_unit_test(bad_snapshot_outputs),
        cmocka_unit_test(movie_written),
        cmocka_unit_test(network_heatmap_written),
        cmocka_unit_test(stress_snapshots_and_overlay),
        cmocka_unit_test(camera_views),
        cmocka_unit_test(missing_font),
        cmocka_unit_test(custom_colours),
        cmocka_unit_test(movie_stress_range),
        cmocka_unit_test(one_link_against_the_tolerance),
        cmocka_unit_test(heatmap_written),
        cmocka_unit_test(legend_scale_bar_and_overlay),
        cmocka_unit_test(movie_scale_bar_only_fixed_view),
        cmocka_unit_test(marks_never_cover_the_sheet),
        cmocka_unit_test(heatmap_scale_and_axes),
        cmocka_unit_test(scene_colormaps),
        cmocka_unit_test(lod_faces_look_like_links),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
