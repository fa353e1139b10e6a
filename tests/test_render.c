/* Tests of the off-screen renderer (src/render): a tiny known scene drawn
 * headless through the build's default backend (OSMesa, or EGL in a build
 * without OSMesa), checked pixel by pixel; and the EGL backend, checked
 * against OSMesa (`test_render --osmesa`, the test test_render_osmesa,
 * skipped with its reason in a build without OSMesa).
 *
 * The main scene is a 64 x 48 image of the world rectangle [0, 64] x [0, 48],
 * one pixel per world unit, so pixel (column i, row j from the top) has its
 * centre at world (i + 0.5, 47.5 - j). Links lie on pixel centres:
 *   passive, horizontal, y = 40.5 (row 7),     x from 8 to 56;
 *   active ON, vertical, x = 20.5 (column 20), y from 4 to 30 (rows 18-44);
 *   active OFF, vertical, x = 44.5 (column 44), same rows.
 * With the default width of 2 pixels the centre line is fully covered, the
 * pixels one away have coverage 1/2 (the soft edge is a linear ramp one
 * pixel wide centred on the line's edge, docs/rendering.md) and two away
 * none.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "render/glctx.h"
#include "render/colormap.h"
#include "render/lod.h"
#include "render/render.h"
#include "run/images.h"
#include "scene/scene.h"

#define W   64
#define H   48
#define TOL 8 /* per channel, of 255, against an expected colour */

static const double SX[] = {8.0, 56.0, 20.5, 20.5, 44.5, 44.5};
static const double SY[] = {40.5, 40.5, 4.0, 30.0, 4.0, 30.0};
static const int SA[] = {0, 2, 4};
static const int SB[] = {1, 3, 5};
static const unsigned char SCAT[] = {ANET_LINK_PASSIVE, ANET_LINK_ACTIVE_ON, ANET_LINK_ACTIVE_OFF};

static anet_draw_list scene(void)
{
    anet_draw_list dl = {6, SX, SY, 3, SA, SB, SCAT, 0, NULL, NULL, 0.0, NULL, NULL, 0.0};
    return dl;
}

static anet_render_desc scene_desc(void)
{
    anet_render_desc d;
    memset(&d, 0, sizeof d);
    d.width = W;
    d.height = H;
    d.view[0] = 0.0;
    d.view[1] = W;
    d.view[2] = 0.0;
    d.view[3] = H;
    static const anet_scene_picture no_colors; /* the scene's default colours */
    anet_images_colors(&no_colors, &d);
    return d;
}

static anet_renderer *make(const anet_render_desc *d)
{
    anet_error err;
    anet_error_reset(&err);
    anet_renderer *r = anet_renderer_alloc(d, &err);
    if (r == NULL)
        fail_msg("anet_renderer_alloc: %s", err.text);
    return r;
}

static unsigned char *draw(anet_renderer *r, const anet_draw_list *dl, int w, int h)
{
    anet_error err;
    anet_error_reset(&err);
    unsigned char *img = malloc((size_t)w * h * 4);
    assert_non_null(img);
    memset(img, 0x5a, (size_t)w * h * 4);
    if (anet_renderer_draw(r, dl, img, &err) != ANET_OK)
        fail_msg("anet_renderer_draw: %s", err.text);
    return img;
}

static const unsigned char *px(const unsigned char *img, int w, int col, int row)
{
    return img + ((size_t)row * w + col) * 4;
}

/* The colour c (RGB in [0, 1]) laid with coverage a over white, in bytes. */
static void over_white(const float c[3], double a, double out[3])
{
    for (int k = 0; k < 3; k++)
        out[k] = 255.0 * (a * c[k] + (1.0 - a));
}

static void expect_px(const unsigned char *img, int col, int row, const float c[3], double a,
                      int tol, const char *what)
{
    const unsigned char *p = px(img, W, col, row);
    double e[3];
    over_white(c, a, e);
    for (int k = 0; k < 3; k++)
        if (fabs(p[k] - e[k]) > tol)
            fail_msg("%s: pixel (col %d, row %d) = (%d, %d, %d), expected (%.0f, %.0f, %.0f) "
                     "+- %d",
                     what, col, row, p[0], p[1], p[2], e[0], e[1], e[2], tol);
    if (p[3] != 255)
        fail_msg("%s: pixel (col %d, row %d) alpha %d, expected 255", what, col, row, p[3]);
}

static void expect_white(const unsigned char *img, int col, int row)
{
    const unsigned char *p = px(img, W, col, row);
    if (p[0] != 255 || p[1] != 255 || p[2] != 255 || p[3] != 255)
        fail_msg("pixel (col %d, row %d) = (%d, %d, %d, %d), expected pure white", col, row, p[0],
                 p[1], p[2], p[3]);
}

/* Strictly between colour c and white in every channel where they differ
 * by more than 2 * TOL, and clear of both. */
static void expect_between(const unsigned char *img, int col, int row, const float c[3])
{
    const unsigned char *p = px(img, W, col, row);
    for (int k = 0; k < 3; k++) {
        double lo = 255.0 * c[k];
        if (255.0 - lo <= 2 * TOL)
            continue;
        if (!(p[k] > lo + TOL && p[k] < 255 - TOL))
            fail_msg("pixel (col %d, row %d) channel %d = %d: not between colour %.0f and white",
                     col, row, k, p[k], lo);
    }
}

/* The default colours as docs/rendering.md gives them (written here, not
 * taken from the code under test). */
#define DOC_PASSIVE    "#1f59d9"
#define DOC_ON         "#d91a1a"
#define DOC_OFF        "#f2a6a6"
#define DOC_NODE       "#404040"
#define DOC_BACKGROUND "#ffffff"

/* The colour c[0..2] is "#rrggbb" hex, to the float's last bit as the run
 * converts a scene's colours (src/run/images.c). */
static void expect_hex(const float c[3], const char *hex, const char *what)
{
    if (strlen(hex) != 7 || hex[0] != '#')
        fail_msg("%s: '%s' is not #rrggbb", what, hex);
    for (int k = 0; k < 3; k++) {
        char byte[3] = {hex[1 + 2 * k], hex[2 + 2 * k], '\0'};
        float want = (float)strtol(byte, NULL, 16) / 255.0f;
        if (c[k] != want)
            fail_msg("%s: channel %d is %.9g, the scene's %s gives %.9g", what, k, c[k], hex, want);
    }
}

/* The pictures' colours into a render description: each picture of the
 * default scene gives its colour keys' values exactly (8-bit sRGB / 255),
 * and a picture without colour keys (a network heat map's) the scene's
 * default colours, the one definition of them. */
static void test_picture_colours(void **state)
{
    (void)state;
    anet_error err;
    anet_error_reset(&err);
    anet_scene *sc = anet_scene_load(NULL, NULL, 0, &err);
    if (sc == NULL)
        fail_msg("default scene: %s", err.text);
    const anet_scene_picture *pics[1 + ANET_MAX_SNAPSHOTS];
    int n = 0;
    pics[n++] = &sc->outputs.movie.pic;
    for (int i = 0; i < sc->n_snapshots; i++)
        pics[n++] = &sc->snapshots[i].pic;
    assert_true(n >= 2); /* the default scene has a movie and snapshots */
    for (int i = 0; i < n; i++) {
        anet_render_desc c;
        memset(&c, 0, sizeof c);
        anet_images_colors(pics[i], &c);
        expect_hex(c.passive, pics[i]->passive_color, "passive");
        expect_hex(c.active_on, pics[i]->on_color, "active ON");
        expect_hex(c.active_off, pics[i]->off_color, "active OFF");
        expect_hex(c.node, pics[i]->node_color, "node");
        expect_hex(c.background, pics[i]->background, "background");
        /* the default scene's pictures in the documented colours */
        expect_hex(c.passive, DOC_PASSIVE, "passive default");
        expect_hex(c.active_on, DOC_ON, "active ON default");
        expect_hex(c.active_off, DOC_OFF, "active OFF default");
    }
    static const anet_scene_picture none;
    anet_render_desc c;
    memset(&c, 0, sizeof c);
    anet_images_colors(&none, &c);
    expect_hex(c.passive, DOC_PASSIVE, "passive");
    expect_hex(c.active_on, DOC_ON, "active ON");
    expect_hex(c.active_off, DOC_OFF, "active OFF");
    expect_hex(c.node, DOC_NODE, "node");
    expect_hex(c.background, DOC_BACKGROUND, "background");
    anet_scene_free(sc);
}

static void test_scene_colours(void **state)
{
    (void)state;
    anet_render_desc d = scene_desc();
    anet_renderer *r = make(&d);
    anet_draw_list dl = scene();
    unsigned char *img = draw(r, &dl, W, H);

    const anet_render_desc c = scene_desc();

    for (int i = 10; i <= 54; i++)
        expect_px(img, i, 7, c.passive, 1.0, TOL, "passive centre line");
    for (int j = 20; j <= 42; j++) {
        expect_px(img, 20, j, c.active_on, 1.0, TOL, "active ON centre line");
        expect_px(img, 44, j, c.active_off, 1.0, TOL, "active OFF centre line");
    }

    /* Far from every link. */
    expect_white(img, 2, 46);
    expect_white(img, 32, 24);
    expect_white(img, 0, 0);
    expect_white(img, W - 1, H - 1);
    expect_white(img, 32, 5); /* two pixels from the passive centre line */
    expect_white(img, 32, 9);
    expect_white(img, 18, 30); /* two from the ON line */
    expect_white(img, 22, 30);

    /* The anti-aliased edges: coverage 1/2 one pixel off the centre line. */
    for (int i = 12; i <= 52; i += 8) {
        expect_between(img, i, 6, c.passive);
        expect_between(img, i, 8, c.passive);
        expect_px(img, i, 6, c.passive, 0.5, 2 * TOL, "passive edge");
        expect_px(img, i, 8, c.passive, 0.5, 2 * TOL, "passive edge");
    }
    for (int j = 22; j <= 40; j += 6) {
        expect_between(img, 19, j, c.active_on);
        expect_between(img, 21, j, c.active_on);
        expect_between(img, 43, j, c.active_off);
        expect_between(img, 45, j, c.active_off);
        expect_px(img, 19, j, c.active_on, 0.5, 2 * TOL, "ON edge");
        expect_px(img, 45, j, c.active_off, 0.5, 2 * TOL, "OFF edge");
    }
    free(img);
    anet_renderer_free(r);
}

static void test_nodes_drawn_over_links(void **state)
{
    (void)state;
    anet_render_desc d = scene_desc();
    d.node_radius = 3.0f;
    anet_renderer *r = make(&d);
    anet_draw_list dl = scene();
    unsigned char *img = draw(r, &dl, W, H);
    const anet_render_desc c = scene_desc();
    /* Node 0 at world (8, 40.5): pixel centres (7.5, 40.5) and (8.5, 40.5)
     * are half a pixel from it, well inside the disc. */
    expect_px(img, 7, 7, c.node, 1.0, TOL, "node 0");
    expect_px(img, 8, 7, c.node, 1.0, TOL, "node 0");
    /* Node 3 at world (20.5, 30): pixel (20, 17) has its centre on it. */
    expect_px(img, 20, 17, c.node, 1.0, TOL, "node 3");
    /* The link between the nodes keeps its colour. */
    expect_px(img, 32, 7, c.passive, 1.0, TOL, "passive link with nodes");
    expect_white(img, 32, 24);
    free(img);
    anet_renderer_free(r);
}

/* Ink of the passive colour along a row or column: 1 per fully covered
 * pixel, from the red channel. */
static double ink(const unsigned char *img, int w, int h, int fixed, int along_row)
{
    double sum = 0.0, full = 255.0 * (1.0 - 0.12);
    int n = along_row ? w : h;
    for (int k = 0; k < n; k++) {
        const unsigned char *p = along_row ? px(img, w, k, fixed) : px(img, w, fixed, k);
        sum += (255.0 - p[0]) / full;
    }
    return sum;
}

static void test_aspect_ratio_kept(void **state)
{
    (void)state;
    /* A square view on a 64 x 48 image: 48 pixels per world unit on both
     * axes, the x range padded to [-1/6, 7/6]. */
    anet_render_desc d = scene_desc();
    d.view[0] = 0.0;
    d.view[1] = 1.0;
    d.view[2] = 0.0;
    d.view[3] = 1.0;
    anet_renderer *r = make(&d);
    /* Horizontal link at y = 0.9 (pixel row 4, centre 0.3 px off the line),
     * vertical at x = 0.1 (column 12, also 0.3 px off); both 0.5 long. */
    static const double x[] = {0.25, 0.75, 0.1, 0.1};
    static const double y[] = {0.9, 0.9, 0.25, 0.75};
    static const int a[] = {0, 2}, b[] = {1, 3};
    static const unsigned char cat[] = {ANET_LINK_PASSIVE, ANET_LINK_PASSIVE};
    anet_draw_list dl = {4, x, y, 2, a, b, cat, 0, NULL, NULL, 0.0, NULL, NULL, 0.0};
    unsigned char *img = draw(r, &dl, W, H);

    int best_row = 0, best_col = 0;
    for (int j = 0; j < H; j++)
        if (ink(img, W, H, j, 1) > ink(img, W, H, best_row, 1))
            best_row = j;
    for (int i = 0; i < W; i++)
        if (ink(img, W, H, i, 0) > ink(img, W, H, best_col, 0))
            best_col = i;
    assert_int_equal(best_row, 4);  /* the rectangle is centred vertically ... */
    assert_int_equal(best_col, 12); /* ... and horizontally */

    double lh = ink(img, W, H, 4, 1), lv = ink(img, W, H, 12, 0);
    print_message("aspect: horizontal link ink %.3f px, vertical %.3f px\n", lh, lv);
    /* 24 px long plus round caps of radius 1; stretched would give 32 vs 24. */
    assert_true(lh > 23.0 && lh < 28.0);
    assert_true(fabs(lh - lv) < 0.05);
    free(img);
    anet_renderer_free(r);
}

/* Renderers of one backend made and freed in sequence and side by side. */
static void renderers_in_sequence(const char *backend)
{
    anet_render_desc d = scene_desc();
    d.backend = backend;
    anet_draw_list dl = scene();

    anet_renderer *r1 = make(&d);
    unsigned char *img1 = draw(r1, &dl, W, H);
    anet_renderer_free(r1);

    /* Another size in between, so a new context is not handed the old
     * buffer by chance. */
    anet_render_desc small = scene_desc();
    small.backend = backend;
    small.width = 20;
    small.height = 10;
    anet_renderer *rs = make(&small);
    free(draw(rs, &dl, 20, 10));
    anet_renderer_free(rs);

    anet_renderer *r2 = make(&d);
    unsigned char *img2 = draw(r2, &dl, W, H);
    assert_memory_equal(img1, img2, (size_t)W * H * 4);

    /* Two alive at once, drawn alternately, then one freed. */
    anet_renderer *r3 = make(&d);
    unsigned char *img3 = draw(r3, &dl, W, H);
    unsigned char *img4 = draw(r2, &dl, W, H);
    anet_renderer_free(r2);
    unsigned char *img5 = draw(r3, &dl, W, H);
    anet_renderer_free(r3);
    assert_memory_equal(img1, img3, (size_t)W * H * 4);
    assert_memory_equal(img1, img4, (size_t)W * H * 4);
    assert_memory_equal(img1, img5, (size_t)W * H * 4);
    free(img1);
    free(img2);
    free(img3);
    free(img4);
    free(img5);
}

static void test_renderers_in_sequence(void **state)
{
    (void)state;
    renderers_in_sequence("osmesa");
}

static void test_same_list_same_pixels(void **state)
{
    (void)state;
    anet_render_desc d = scene_desc();
    d.node_radius = 2.5f;
    anet_renderer *r = make(&d);
    anet_draw_list dl = scene();
    unsigned char *a = draw(r, &dl, W, H);
    unsigned char *b = draw(r, &dl, W, H);
    assert_memory_equal(a, b, (size_t)W * H * 4);
    free(a);
    free(b);
    anet_renderer_free(r);
}

/* A rectangle of two triangles, world = pixels, shaded by node values over
 * [-1, 1]: uniform values give the colour map's colour of that value
 * everywhere inside (values beyond the range clamp to the ends); values
 * linear in x give, at each pixel centre, the map's colour of the value
 * there (values are interpolated, not colours); outside stays white; a link
 * drawn with them lies on top. */
static const double RX[] = {8.0, 56.0, 56.0, 8.0};
static const double RY[] = {8.0, 8.0, 40.0, 40.0};
static const int RF[] = {0, 1, 2, 0, 2, 3};

static void expect_rgb(const unsigned char *img, int col, int row, const unsigned char e[3],
                       int tol, const char *what)
{
    const unsigned char *p = px(img, W, col, row);
    for (int k = 0; k < 3; k++)
        if (abs(p[k] - e[k]) > tol)
            fail_msg("%s: pixel (col %d, row %d) = (%d, %d, %d), expected (%d, %d, %d) +- %d", what,
                     col, row, p[0], p[1], p[2], e[0], e[1], e[2], tol);
}

static void test_faces_show_the_colour_map(void **state)
{
    (void)state;
    const anet_colormap *cm = anet_colormap_lookup(NULL);
    anet_render_desc d = scene_desc();
    anet_renderer *r = make(&d);
    double v[4];
    anet_draw_list dl = {4, RX, RY, 0, NULL, NULL, NULL, 2, RF, v, 1.0, NULL, NULL, 0.0};
    unsigned char e[3];

    double uniform[] = {0.5, -0.25, 0.0, 5.0, -5.0};
    for (size_t c = 0; c < sizeof uniform / sizeof *uniform; c++) {
        for (int i = 0; i < 4; i++)
            v[i] = uniform[c];
        unsigned char *img = draw(r, &dl, W, H);
        anet_colormap_symmetric_u8(cm, uniform[c], 1.0, e);
        for (int row = 9; row < 39; row += 3)
            for (int col = 9; col < 55; col += 5)
                expect_rgb(img, col, row, e, 2, "uniform value");
        expect_white(img, 4, 4);
        expect_white(img, 60, 44);
        free(img);
    }

    /* v = -1 at x = 8, +1 at x = 56: v(x) = (x - 32) / 24 */
    v[0] = v[3] = -1.0;
    v[1] = v[2] = 1.0;
    unsigned char *img = draw(r, &dl, W, H);
    for (int col = 8; col < 56; col++) {
        anet_colormap_symmetric_u8(cm, (col + 0.5 - 32.0) / 24.0, 1.0, e);
        for (int row = 10; row < 38; row += 9) /* image row = H - 1 - pixel row from the bottom */
            expect_rgb(img, col, row, e, 3, "value linear in x");
    }
    free(img);

    /* a passive link across the middle, over the shaded rectangle */
    static const double lx[] = {8.0, 56.0, 56.0, 8.0, 12.0, 52.0};
    static const double ly[] = {8.0, 8.0, 40.0, 40.0, 24.5, 24.5};
    static const int la[] = {4}, lb[] = {5};
    static const unsigned char lc[] = {ANET_LINK_PASSIVE};
    double lv[] = {0.8, 0.8, 0.8, 0.8, 0.0, 0.0};
    anet_draw_list both = {6, lx, ly, 1, la, lb, lc, 2, RF, lv, 1.0, NULL, NULL, 0.0};
    img = draw(r, &both, W, H);
    float passive[3] = {0.12f, 0.35f, 0.85f};
    expect_px(img, 32, H - 1 - 24, passive, 1.0, TOL, "link over the triangles");
    anet_colormap_symmetric_u8(cm, 0.8, 1.0, e);
    expect_rgb(img, 32, H - 1 - 30, e, 2, "triangles beside the link");
    free(img);
    anet_renderer_free(r);
}

/* The largest channel difference of two images of n bytes; *ndiff gets the
 * number of bytes that differ. */
static int image_diff(const unsigned char *a, const unsigned char *b, size_t n, size_t *ndiff)
{
    int worst = 0;
    *ndiff = 0;
    for (size_t i = 0; i < n; i++) {
        int dv = abs(a[i] - b[i]);
        if (dv > 0)
            (*ndiff)++;
        if (dv > worst)
            worst = dv;
    }
    return worst;
}

/* Without MSAA (samples = 1) the links' coverage anti-aliasing gives the
 * image MSAA gives, within 1/255 (docs/rendering.md): 60 links at random
 * angles and lengths, random widths from 0.5 to 4 pixels, with nodes. */
/* Links coloured by a value per link: the colour map's colour of the value
 * over [-r, r] at the link's centre, whatever the category. */
static void test_links_by_value(void **state)
{
    (void)state;
    const anet_colormap *cm = anet_colormap_lookup(NULL);
    anet_render_desc d = scene_desc();
    d.link_width = 5.0f;
    anet_renderer *r = make(&d);
    double val[3] = {2.0, -0.5, 0.25}; /* r = 2: the red end, light blue, near white */
    anet_draw_list dl = scene();
    dl.link_value = val;
    dl.value_range = 2.0;
    unsigned char *img = draw(r, &dl, W, H);
    unsigned char e[3];
    /* link 0 horizontal at y = 40.5 (row 7), links 1 and 2 vertical at x = 20.5, 44.5 */
    anet_colormap_symmetric_u8(cm, 2.0, 2.0, e);
    expect_rgb(img, 32, H - 1 - 40, e, 2, "link of value +r");
    anet_colormap_symmetric_u8(cm, -0.5, 2.0, e);
    expect_rgb(img, 20, H - 1 - 17, e, 2, "link of value -r/4");
    anet_colormap_symmetric_u8(cm, 0.25, 2.0, e);
    expect_rgb(img, 44, H - 1 - 17, e, 2, "link of value r/8");
    free(img);
    val[1] = INFINITY;
    anet_error err;
    anet_error_reset(&err);
    img = malloc((size_t)W * H * 4);
    assert_int_equal(anet_renderer_draw(r, &dl, img, &err), ANET_EINPUT);
    assert_non_null(strstr(err.text, "link 1 has value inf"));
    free(img);
    anet_renderer_free(r);
}

static void test_single_sample_matches_msaa(void **state)
{
    (void)state;
    enum { N = 120, L = 60 };
    double x[N], y[N];
    int a[L], b[L];
    unsigned char cat[L];
    uint64_t s = 12345;
    for (int i = 0; i < N; i++) {
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        x[i] = 2.0 + 60.0 * (double)(s >> 11) / 9007199254740992.0;
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        y[i] = 2.0 + 44.0 * (double)(s >> 11) / 9007199254740992.0;
    }
    for (int l = 0; l < L; l++) {
        a[l] = 2 * l;
        b[l] = 2 * l + 1;
        cat[l] = (unsigned char)(l % 3);
    }
    anet_draw_list dl = {N, x, y, L, a, b, cat, 0, NULL, NULL, 0.0, NULL, NULL, 0.0};
    static const float widths[] = {0.5f, 1.0f, 2.0f, 3.3f, 4.0f};
    for (size_t k = 0; k < sizeof widths / sizeof *widths; k++) {
        unsigned char *img[2];
        for (int m = 0; m < 2; m++) {
            anet_render_desc d = scene_desc();
            d.samples = m == 0 ? 1 : 4;
            d.link_width = widths[k];
            d.node_radius = widths[k];
            anet_renderer *r = make(&d);
            img[m] = draw(r, &dl, W, H);
            anet_renderer_free(r);
        }
        size_t ndiff;
        int worst = image_diff(img[0], img[1], (size_t)W * H * 4, &ndiff);
        if (worst > 1)
            fail_msg("width %g: samples 1 and 4 differ by %d/255", widths[k], worst);
        free(img[0]);
        free(img[1]);
    }
}

static void test_bad_input(void **state)
{
    (void)state;
    anet_error err;
    anet_render_desc d = scene_desc();

    d.width = 0;
    d.height = 0;
    anet_error_reset(&err);
    assert_null(anet_renderer_alloc(&d, &err));
    assert_int_equal(err.status, ANET_EINPUT);
    assert_non_null(strstr(err.text, "0 x 0"));

    d = scene_desc();
    d.backend = "nope";
    anet_error_reset(&err);
    assert_null(anet_renderer_alloc(&d, &err));
    assert_int_equal(err.status, ANET_EINPUT);
    assert_non_null(strstr(err.text, "render: unknown GL backend 'nope' (known: "));
    const anet_gl_backend *known;
    for (int i = 0; (known = anet_gl_backend_at(i)) != NULL; i++)
        assert_non_null(strstr(err.text, known->name));
    assert_non_null(strstr(err.text, "egl"));

    d = scene_desc();
    d.view[1] = d.view[0]; /* empty x range */
    anet_error_reset(&err);
    assert_null(anet_renderer_alloc(&d, &err));
    assert_int_equal(err.status, ANET_EINPUT);

    d = scene_desc();
    d.samples = 1000;
    anet_error_reset(&err);
    assert_null(anet_renderer_alloc(&d, &err));
    assert_int_equal(err.status, ANET_EINPUT);
    assert_non_null(strstr(err.text, "GL_MAX_SAMPLES"));

    /* A link to a node that does not exist: refused, the renderer still works. */
    d = scene_desc();
    anet_renderer *r = make(&d);
    static const int bad_b[] = {1, 3, 6};
    anet_draw_list dl = scene();
    dl.b = bad_b;
    unsigned char *img = malloc((size_t)W * H * 4);
    assert_non_null(img);
    anet_error_reset(&err);
    assert_int_equal(anet_renderer_draw(r, &dl, img, &err), ANET_EINPUT);
    assert_non_null(strstr(err.text, "link 2"));
    /* triangles: a corner outside the nodes, a value that is not finite, a
     * range that is not > 0, an unknown colour map */
    double vals[4] = {0.0, 0.0, 0.0, 0.0};
    static const int bad_f[] = {0, 1, 4};
    anet_draw_list fl = {4, RX, RY, 0, NULL, NULL, NULL, 1, bad_f, vals, 1.0, NULL, NULL, 0.0};
    anet_error_reset(&err);
    assert_int_equal(anet_renderer_draw(r, &fl, img, &err), ANET_EINPUT);
    assert_non_null(strstr(err.text, "triangle 0 has corner 4"));
    fl.faces = RF;
    vals[2] = NAN;
    anet_error_reset(&err);
    assert_int_equal(anet_renderer_draw(r, &fl, img, &err), ANET_EINPUT);
    assert_non_null(strstr(err.text, "node 2 has value nan"));
    vals[2] = 0.0;
    fl.value_range = 0.0;
    anet_error_reset(&err);
    assert_int_equal(anet_renderer_draw(r, &fl, img, &err), ANET_EINPUT);
    assert_non_null(strstr(err.text, "value range 0"));
    free(img);
    d.colormap = "rainbow";
    anet_error_reset(&err);
    assert_null(anet_renderer_alloc(&d, &err));
    assert_non_null(strstr(err.text, "unknown colour map 'rainbow'"));
    dl = scene();
    free(draw(r, &dl, W, H));
    anet_renderer_free(r);
    anet_renderer_free(NULL);
}

/* ---- the links' level of detail (render/lod.h) ------------------------- */

/* The threshold: sqrt(3) (w - 1) within [1, 2]; 0 is the default width 2. */
static void test_lod_threshold(void **state)
{
    (void)state;
    assert_true(fabs(anet_lod_threshold(2.0) - sqrt(3.0)) < 1e-12);
    assert_true(anet_lod_threshold(0.0) == anet_lod_threshold(2.0));
    assert_true(anet_lod_threshold(1.0) == 1.0);              /* sqrt(3) * 0, raised to 1 */
    assert_true(anet_lod_threshold(0.5) == 1.0);              /* thin lines: a pixel a link */
    assert_true(anet_lod_threshold(4.0) == 2.0);              /* 5.2, kept to 2 */
    assert_true(fabs(anet_lod_threshold(1.5) - 1.0) < 1e-12); /* 0.866 -> 1 */
    /* at the threshold the flat sheet's triangle (inradius s / (2 sqrt 3))
     * is exactly covered by the default lines */
    double r = anet_lod_threshold(2.0) / (2.0 * sqrt(3.0));
    assert_true(anet_lod_coverage(r, 2.0) == 1.0);
    assert_true(anet_lod_coverage(1.01 * r, 2.0) < 1.0);
}

/* The coverage of an equilateral triangle of inradius r by lines of width
 * w on its edges, counted as anet_lod_coverage defines its first term
 * (each point covered by its nearest edge's line, links.frag's ramp), by
 * sampling a fine grid of points: the formula's integral must agree to
 * 0.3%, and the result is the larger of it and 1 - exp(-2 h o / r). */
static void test_lod_coverage(void **state)
{
    (void)state;
    static const double rs[] = {0.3, 0.6, 1.0, 2.0, 4.0, 10.0};
    static const double ws[] = {0.5, 1.0, 2.0, 3.0};
    for (size_t iw = 0; iw < sizeof ws / sizeof *ws; iw++)
        for (size_t ir = 0; ir < sizeof rs / sizeof *rs; ir++) {
            double w = ws[iw], r = rs[ir];
            double h = 0.5 * (w > 1.0 ? w : 1.0), o = w < 1.0 ? w : 1.0;
            double side = 2.0 * sqrt(3.0) * r, top = side * sqrt(3.0) / 2.0;
            const int n = 600;
            double sum = 0.0;
            long inside = 0;
            for (int j = 0; j < n; j++)
                for (int i = 0; i < n; i++) {
                    double x = (i + 0.5) * side / n, y = (j + 0.5) * top / n;
                    /* distances to the three edges (bottom, right, left) */
                    double d0 = y;
                    double d1 = (sqrt(3.0) * (side - x) - y) / 2.0;
                    double d2 = (sqrt(3.0) * x - y) / 2.0;
                    if (d1 < 0.0 || d2 < 0.0)
                        continue;
                    double t = fmin(d0, fmin(d1, d2));
                    double c = h + 0.5 - t;
                    sum += o * (c < 0.0 ? 0.0 : c > 1.0 ? 1.0 : c);
                    inside++;
                }
            double nearest = sum / inside, poisson = 1.0 - exp(-2.0 * h * o / r);
            double want = fmax(nearest, poisson), got = anet_lod_coverage(r, w);
            if (fabs(got - want) > 0.003)
                fail_msg("w = %g, r = %g: coverage %.5f, sampled %.5f (nearest edge %.5f, "
                         "1 - exp(-ink) %.5f)",
                         w, r, got, want, nearest, poisson);
        }
    /* decreasing in r; 1 for a degenerate triangle */
    for (double r = 0.1; r < 50.0; r *= 1.3)
        assert_true(anet_lod_coverage(r * 1.3, 2.0) <= anet_lod_coverage(r, 2.0));
    assert_true(anet_lod_coverage(0.0, 2.0) == 1.0);
}

/* A unit square of two triangles (0, 1, 3) and (0, 3, 2) and its five
 * links: each triangle finds its three, coloured by their mean; a link
 * missing leaves -1, the mean of the others and 2/3 of the coverage. */
static void test_lod_face_colours(void **state)
{
    (void)state;
    static const double x[] = {0.0, 1.0, 0.0, 1.0}, y[] = {0.0, 0.0, 1.0, 1.0};
    static const int a[] = {0, 1, 3, 2, 0}, b[] = {1, 3, 2, 0, 3};
    static const unsigned char cat[] = {ANET_LINK_PASSIVE, ANET_LINK_ACTIVE_ON,
                                        ANET_LINK_ACTIVE_OFF, ANET_LINK_PASSIVE,
                                        ANET_LINK_ACTIVE_ON};
    static const int faces[] = {0, 1, 3, 0, 3, 2};
    anet_error err;
    anet_error_reset(&err);
    int *fl = NULL;
    assert_int_equal(anet_lod_face_links(4, 5, a, b, 2, faces, &fl, &err), ANET_OK);
    static const int want_fl[] = {0, 1, 4, 4, 2, 3};
    for (int k = 0; k < 6; k++)
        assert_int_equal(fl[k], want_fl[k]);
    anet_render_desc d = scene_desc();
    anet_draw_list dl = {4, x, y, 5, a, b, cat, 2, faces, NULL, 0.0, NULL, NULL, 0.0};
    unsigned char rgba[8];
    /* at 1 pixel per unit the inradius is 0.29 px: covered */
    anet_lod_face_colors(&dl, fl, &d, 1.0, rgba);
    const float *p = d.passive, *on = d.active_on, *off = d.active_off;
    for (int k = 0; k < 3; k++) {
        assert_int_equal(rgba[k], (int)lround(255.0 * (p[k] + 2.0 * on[k]) / 3.0));
        assert_int_equal(rgba[4 + k], (int)lround(255.0 * (on[k] + off[k] + p[k]) / 3.0));
    }
    assert_int_equal(rgba[3], 255);
    assert_int_equal(rgba[7], 255);
    /* at 100 pixels per unit: inradius 100 / (2 + sqrt 2) px, its coverage */
    anet_lod_face_colors(&dl, fl, &d, 100.0, rgba);
    double r = 100.0 / (2.0 + sqrt(2.0));
    assert_int_equal(rgba[3], (int)lround(255.0 * anet_lod_coverage(r, 0.0)));
    assert_true(rgba[3] < 40);
    free(fl);
    /* without the diagonal: each triangle has two links */
    assert_int_equal(anet_lod_face_links(4, 4, a, b, 2, faces, &fl, &err), ANET_OK);
    assert_int_equal(fl[2], -1);
    assert_int_equal(fl[3], -1);
    anet_lod_face_colors(&dl, fl, &d, 1.0, rgba);
    for (int k = 0; k < 3; k++)
        assert_int_equal(rgba[k], (int)lround(255.0 * (p[k] + on[k]) / 2.0));
    assert_int_equal(rgba[3], 170); /* 2/3 */
    free(fl);
    /* a corner or a link end that is not a node */
    static const int bad[] = {0, 1, 4};
    anet_error_reset(&err);
    assert_int_equal(anet_lod_face_links(4, 5, a, b, 1, bad, &fl, &err), ANET_EINPUT);
    assert_non_null(strstr(err.text, "triangle 0 has corner 4"));
    assert_null(fl);
    anet_error_reset(&err);
    assert_int_equal(anet_lod_face_links(3, 5, a, b, 1, faces, &fl, &err), ANET_EINPUT);
    assert_non_null(strstr(err.text, "link 1 joins nodes 1 and 3"));
}

/* The coarse mesh: the step floor(threshold / s); a 5 x 7 grid (rows x
 * cols) at step 2 has cells of columns [0, 2], [2, 4], [4, 6] and rows
 * [0, 2], [2, 4], each two triangles on grid nodes; the fine triangles of
 * a uniform colour give their cells that colour, covered; a cell missing
 * half its fine triangles has half the coverage; a cell whose sheet folds
 * (a node moved over its neighbours) is drawn by its fine triangles, and
 * its neighbours meet them along the fine nodes. */
static void test_lod_coarse(void **state)
{
    (void)state;
    assert_int_equal(anet_lod_step(15.2, 2.0), 1);
    assert_int_equal(anet_lod_step(1.0, 2.0), 1);
    assert_int_equal(anet_lod_step(0.87, 2.0), 1);
    assert_int_equal(anet_lod_step(0.866, 2.0), 2);
    assert_int_equal(anet_lod_step(0.746, 0.0), 2); /* 1000 x 1000 at 1280 x 720 */
    assert_int_equal(anet_lod_step(0.373, 2.0), 4); /* 2000 x 2000 */
    const int rows = 5, cols = 7, n = rows * cols;
    double x[35], y[35];
    for (int j = 0; j < rows; j++)
        for (int i = 0; i < cols; i++) {
            x[j * cols + i] = i;
            y[j * cols + i] = j;
        }
    /* the fine triangles: two a grid square (i, j), counter-clockwise */
    int fine[2 * 4 * 6 * 3], nf = 0;
    for (int j = 0; j + 1 < rows; j++)
        for (int i = 0; i + 1 < cols; i++) {
            int p = j * cols + i, q = p + 1, u = p + cols, v = u + 1;
            int f[6] = {p, q, v, p, v, u};
            memcpy(fine + 3 * nf, f, sizeof f);
            nf += 2;
        }
    anet_error err;
    anet_error_reset(&err);
    anet_lod_coarse *c = anet_lod_coarse_alloc(rows, cols, 2, nf, fine, &err);
    assert_non_null(c);
    assert_int_equal(c->n_cells, 6);
    /* the last cell: columns [4, 6], rows [2, 4] */
    static const int last[6] = {2 * 7 + 4, 2 * 7 + 6, 4 * 7 + 6, 2 * 7 + 4, 4 * 7 + 6, 4 * 7 + 4};
    assert_memory_equal(c->cell_faces + 6 * 5, last, sizeof last);
    for (int t = 0; t < nf; t++) {
        int sq = t / 2, i = sq % (cols - 1), j = sq / (cols - 1);
        assert_int_equal(c->cell_of[t], (j / 2) * 3 + i / 2);
    }
    unsigned char rgba[48 * 4];
    for (int t = 0; t < nf; t++) {
        unsigned char col[4] = {217, 26, 26, 255};
        if (t / 2 % (cols - 1) >= 4 && t / 2 / (cols - 1) >= 2) /* the last cell's: blue */
            col[0] = 31, col[1] = 89, col[2] = 217;
        memcpy(rgba + 4 * t, col, 4);
    }
    /* the last cell's squares (4, 2) and (4, 3) without their triangles */
    rgba[4 * (2 * (2 * 6 + 4)) + 3] = rgba[4 * (2 * (2 * 6 + 4) + 1) + 3] = 0;
    rgba[4 * (2 * (3 * 6 + 4)) + 3] = rgba[4 * (2 * (3 * 6 + 4) + 1) + 3] = 0;
    anet_draw_list dl = {n, x, y, 0, NULL, NULL, NULL, nf, fine, NULL, 0.0, NULL, rgba, 0.25};
    assert_int_equal(anet_lod_coarse_mesh(c, &dl, rgba, &err), 12);
    assert_int_equal(c->n_folded, 0);
    for (int cell = 0; cell < 5; cell++) {
        static const unsigned char red[4] = {217, 26, 26, 255};
        assert_memory_equal(c->rgba + 8 * cell, red, 4);
        assert_memory_equal(c->rgba + 8 * cell + 4, red, 4);
        assert_memory_equal(c->faces + 6 * cell, c->cell_faces + 6 * cell, 6 * sizeof(int));
    }
    static const unsigned char half_blue[4] = {31, 89, 217, 128};
    assert_memory_equal(c->rgba + 8 * 5, half_blue, 4);
    assert_memory_equal(c->rgba + 8 * 5 + 4, half_blue, 4);
    /* node (1, 1), inside the first cell, moved over (2, 1): folded */
    x[1 * cols + 1] = 2.5;
    /* cell 0 by its 8 fine triangles; cells 1 and 3, beside it, by fans
     * of 5 from their middle nodes through the node they share with it
     * half way along the side; cells 2, 4, 5 by 2 */
    assert_int_equal(anet_lod_coarse_mesh(c, &dl, rgba, &err), 8 + 5 + 2 + 5 + 2 + 2);
    assert_int_equal(c->n_folded, 1);
    assert_memory_equal(c->faces, fine, 3 * sizeof(int)); /* the cell's first fine triangle */
    static const int fan1[15] = {10, 2, 4, 10, 4, 18, 10, 18, 16, 10, 16, 9, 10, 9, 2};
    assert_memory_equal(c->faces + 3 * 8, fan1, sizeof fan1);
    anet_lod_coarse_free(c);
    anet_lod_coarse_free(NULL);
    /* a corner outside the grid; a grid of one row */
    fine[0] = n;
    anet_error_reset(&err);
    assert_null(anet_lod_coarse_alloc(rows, cols, 2, nf, fine, &err));
    assert_int_equal(err.status, ANET_EINPUT);
    assert_null(anet_lod_coarse_alloc(1, cols, 2, 0, fine, &err));
}

/* Rectangles of two triangles each in colours of their own on the 64 x 48
 * image (1 pixel a unit): A over x in [4, 36], B over [28, 60], C over
 * [30, 34], all y in [4, 44]. Where one is, its colour; where B lies over
 * A, B's colour times 0.75 (one layer more, shade 0.25); where C too,
 * times 0.75^2; half coverage blends half way to white; a triangle of
 * alpha 0 neither draws nor counts. */
static void test_coloured_triangles(void **state)
{
    (void)state;
    double x[16], y[16];
    int faces[24];
    static const double x0[] = {4.0, 28.0, 30.0, 8.0}, x1[] = {36.0, 60.0, 34.0, 12.0};
    for (int q = 0; q < 4; q++) {
        double xs[4] = {x0[q], x1[q], x0[q], x1[q]}, ys[4] = {4.0, 4.0, 44.0, 44.0};
        for (int k = 0; k < 4; k++) {
            x[4 * q + k] = xs[k];
            y[4 * q + k] = ys[k];
        }
        int f[6] = {4 * q, 4 * q + 1, 4 * q + 3, 4 * q, 4 * q + 3, 4 * q + 2};
        memcpy(faces + 6 * q, f, sizeof f);
    }
    unsigned char rgba[32];
    static const unsigned char cols[4][4] = {
        {217, 26, 26, 255}, {31, 89, 217, 255}, {40, 160, 40, 255}, {0, 0, 0, 0}};
    for (int t = 0; t < 8; t++)
        memcpy(rgba + 4 * t, cols[t / 2], 4);
    anet_render_desc d = scene_desc();
    anet_renderer *r = make(&d);
    anet_draw_list dl = {16, x, y, 0, NULL, NULL, NULL, 8, faces, NULL, 0.0, NULL, rgba, 0.25};
    unsigned char *img = draw(r, &dl, W, H);
    float fa[3], fb[3], fc[3];
    for (int k = 0; k < 3; k++) {
        fa[k] = cols[0][k] / 255.0f;
        fb[k] = cols[1][k] / 255.0f;
        fc[k] = cols[2][k] / 255.0f;
    }
    float fb1[3], fc2[3], fa_half[3];
    for (int k = 0; k < 3; k++) {
        fb1[k] = 0.75f * fb[k];
        fc2[k] = 0.5625f * fc[k];
    }
    /* rows 10 and 30: y = 37.5, 17.5 */
    for (int row = 10; row <= 30; row += 20) {
        expect_px(img, 10, row, fa, 1.0, 2, "A alone (the alpha-0 rectangle over it)");
        expect_px(img, 26, row, fa, 1.0, 2, "A alone");
        expect_px(img, 29, row, fb1, 1.0, 2, "B over A: two layers");
        expect_px(img, 32, row, fc2, 1.0, 2, "C over B over A: three layers");
        expect_px(img, 35, row, fb1, 1.0, 2, "B over A");
        expect_px(img, 50, row, fb, 1.0, 2, "B alone");
        expect_white(img, 62, row);
        expect_white(img, 2, row);
    }
    expect_white(img, 20, 2); /* above the rectangles */
    free(img);
    /* no shade: B simply over A; half coverage: half way to white */
    dl.face_overlap_shade = 0.0;
    for (int t = 0; t < 2; t++)
        rgba[4 * t + 3] = 128;
    img = draw(r, &dl, W, H);
    for (int k = 0; k < 3; k++)
        fa_half[k] = fa[k];
    expect_px(img, 10, 20, fa_half, 128.0 / 255.0, 2, "A at half coverage");
    expect_px(img, 29, 20, fb, 1.0, 2, "B over A, not darkened");
    expect_px(img, 32, 20, fc, 1.0, 2, "C over B over A, not darkened");
    free(img);
    /* shaded triangles of values under coloured ones */
    double vals[16] = {0};
    dl.node_value = vals;
    dl.value_range = 1.0;
    dl.face_overlap_shade = 0.25;
    for (int t = 0; t < 2; t++)
        rgba[4 * t + 3] = 255;
    img = draw(r, &dl, W, H);
    expect_px(img, 10, 20, fa, 1.0, 2, "A over the value-shaded triangles");
    expect_px(img, 29, 20, fb1, 1.0, 2, "B over A over the value-shaded triangles");
    free(img);
    /* bad: a shade outside [0, 1); triangles with neither values nor colours */
    anet_error err;
    img = malloc((size_t)W * H * 4);
    assert_non_null(img);
    dl.face_overlap_shade = 1.0;
    anet_error_reset(&err);
    assert_int_equal(anet_renderer_draw(r, &dl, img, &err), ANET_EINPUT);
    assert_non_null(strstr(err.text, "face_overlap_shade = 1"));
    dl.face_overlap_shade = 0.0;
    dl.node_value = NULL;
    dl.face_rgba = NULL;
    anet_error_reset(&err);
    assert_int_equal(anet_renderer_draw(r, &dl, img, &err), ANET_EINPUT);
    assert_non_null(strstr(err.text, "triangle colours"));
    free(img);
    anet_renderer_free(r);
}

/* Run by itself (test_render --no-context): Mesa then offers no 3.3 core
 * context, and both the backend and the renderer must say so. */
/* Backend `name` makes no context, its error names it (`what`, e.g.
 * "no GL context (OSMesa)"); returns the backend. */
static const anet_gl_backend *expect_no_context(const char *name, const char *what)
{
    const anet_gl_backend *b = anet_gl_backend_lookup(name);
    assert_non_null(b);
    anet_error err;
    anet_error_reset(&err);
    assert_null(b->create(W, H, &err));
    assert_int_equal(err.status, ANET_EIO);
    print_message("%s, no context: %s\n", name, err.text);
    assert_non_null(strstr(err.text, what));
    return b;
}

/* The default backend (OSMesa, or EGL in a build without it) and a
 * renderer on it. */
static void test_no_context_is_an_error(void **state)
{
    (void)state;
    const char *what =
        anet_gl_osmesa_absent() == NULL ? "no GL context (OSMesa)" : "no GL context (EGL)";
    const anet_gl_backend *b = expect_no_context(anet_gl_backend_lookup(NULL)->name, what);
    assert_ptr_equal(anet_gl_backend_lookup(NULL), b);
    assert_null(anet_gl_backend_lookup("egl-none"));
    anet_render_desc d = scene_desc();
    anet_error err;
    anet_error_reset(&err);
    assert_null(anet_renderer_alloc(&d, &err));
    assert_int_equal(err.status, ANET_EIO);
    assert_non_null(strstr(err.text, what));
}

/* The backends this build has: with OSMesa, osmesa (the default) and egl;
 * without it (-DANET_OSMESA=OFF, or not found), egl alone and the default,
 * and osmesa asked for is bad input saying that this build has no OSMesa,
 * why, and how to get it. */
static void test_backends_of_this_build(void **state)
{
    (void)state;
    const anet_gl_backend *egl = anet_gl_backend_lookup("egl");
    assert_non_null(egl);
    assert_string_equal(egl->name, "egl");
    char names[128];
    anet_gl_backend_names(names, sizeof names);
    anet_error err;
    anet_error_reset(&err);
    const char *absent = anet_gl_osmesa_absent();
    if (absent == NULL) {
        const anet_gl_backend *osm = anet_gl_backend_lookup("osmesa");
        assert_non_null(osm);
        assert_string_equal(osm->name, "osmesa");
        assert_ptr_equal(anet_gl_backend_lookup(NULL), osm);
        assert_ptr_equal(anet_gl_backend_lookup(""), osm);
        assert_ptr_equal(anet_gl_backend_at(0), osm);
        assert_ptr_equal(anet_gl_backend_at(1), egl);
        assert_null(anet_gl_backend_at(2));
        assert_string_equal(names, "osmesa, egl");
        assert_ptr_equal(anet_gl_backend_find("osmesa", "render", ANET_EINPUT, &err), osm);
        assert_int_equal(err.status, ANET_OK);
    } else {
        print_message("this build has no OSMesa: %s\n", absent);
        assert_true(strlen(absent) > 10);
        assert_null(anet_gl_backend_lookup("osmesa"));
        assert_ptr_equal(anet_gl_backend_lookup(NULL), egl);
        assert_ptr_equal(anet_gl_backend_lookup(""), egl);
        assert_ptr_equal(anet_gl_backend_at(0), egl);
        assert_null(anet_gl_backend_at(1));
        assert_string_equal(names, "egl");
        assert_null(anet_gl_backend_find("osmesa", "render", ANET_EINPUT, &err));
        print_message("osmesa asked for: %s\n", err.text);
        assert_int_equal(err.status, ANET_EINPUT);
        assert_non_null(
            strstr(err.text, "render: GL backend 'osmesa': this build of anet has no OSMesa ("));
        assert_non_null(strstr(err.text, absent));
        assert_non_null(strstr(err.text, "libosmesa6-dev"));
        assert_non_null(strstr(err.text, "-DANET_OSMESA=ON"));
        /* and so does a renderer asked for it */
        anet_render_desc d = scene_desc();
        d.backend = "osmesa";
        anet_error_reset(&err);
        assert_null(anet_renderer_alloc(&d, &err));
        assert_int_equal(err.status, ANET_EINPUT);
        assert_non_null(strstr(err.text, "this build of anet has no OSMesa"));
    }
    assert_ptr_equal(anet_gl_backend_find("egl", "render", ANET_EINPUT, &err), egl);
    assert_ptr_equal(anet_gl_backend_find(NULL, "render", ANET_EINPUT, &err),
                     anet_gl_backend_lookup(NULL));
    /* an unknown name: the status asked for, this build's names */
    anet_error_reset(&err);
    assert_null(anet_gl_backend_find("vulkan", "--gl", ANET_EUSAGE, &err));
    assert_int_equal(err.status, ANET_EUSAGE);
    char want[256];
    snprintf(want, sizeof want, "--gl: unknown GL backend 'vulkan' (known: %s)", names);
    assert_string_equal(err.text, want);
    /* the names cut to a small buffer, still terminated */
    char small[5];
    memset(small, 'x', sizeof small);
    anet_gl_backend_names(small, sizeof small);
    assert_int_equal(strlen(small), absent == NULL ? 4 : 3);
    assert_int_equal(strncmp(small, names, strlen(small)), 0);
}

/* A GALLIUM_DRIVER OSMesa cannot start is an error, not a crash in Mesa. */
static void test_bad_gallium_driver_is_an_error(void **state)
{
    (void)state;
    const char *old = getenv("GALLIUM_DRIVER");
    char *saved = old != NULL ? strdup(old) : NULL;
    setenv("GALLIUM_DRIVER", "no-such-driver", 1);
    anet_render_desc d = scene_desc();
    d.backend = "osmesa";
    anet_error err;
    anet_error_reset(&err);
    assert_null(anet_renderer_alloc(&d, &err));
    if (saved != NULL)
        setenv("GALLIUM_DRIVER", saved, 1);
    else
        unsetenv("GALLIUM_DRIVER");
    free(saved);
    assert_int_equal(err.status, ANET_EIO);
    assert_non_null(strstr(err.text, "no GL context (OSMesa)"));
    assert_non_null(strstr(err.text, "no-such-driver"));
}

static void test_info_and_default_view(void **state)
{
    (void)state;
    anet_render_desc d = scene_desc();
    memset(d.view, 0, sizeof d.view); /* fit the nodes */
    d.link_width = 0.5f;              /* thinner than a pixel: drawn fainter */
    anet_renderer *r = make(&d);
    const char *info = anet_renderer_info(r);
    print_message("renderer: %s\n", info);
    assert_true(strlen(info) > 2);
    assert_non_null(strstr(info, "; "));
    if (strstr(info, "llvmpipe") == NULL)
        print_message("note: not llvmpipe\n");

    anet_draw_list dl = scene();
    unsigned char *img = draw(r, &dl, W, H);
    /* The nodes span 48 x 36.5 world units, 5% margin: every link shows,
     * fainter than a full-width line but not white. */
    int inked = 0, full = 0;
    for (size_t k = 0; k < (size_t)W * H; k++) {
        if (img[4 * k + 2] < 250)
            inked++;
        if (img[4 * k] < 100)
            full++;
    }
    assert_true(inked > 40);
    assert_int_equal(full, 0);
    free(img);
    anet_renderer_free(r);
}

/* ---- the EGL backend ----------------------------------------------------- */

/* Test hook in glctx_egl.c: the GL major version the EGL backend asks for
 * (0: the normal 3), to make context creation fail on purpose. */
extern int anet_glctx_egl_test_major;

static unsigned char *draw_on(const char *backend, anet_render_desc d, const anet_draw_list *dl)
{
    d.backend = backend;
    anet_renderer *r = make(&d);
    unsigned char *img = draw(r, dl, d.width, d.height);
    anet_renderer_free(r);
    return img;
}

/* Both backends run llvmpipe, so the same draw list should give the same
 * pixels; 1/255 is allowed for a rounding difference between the two
 * builds of the driver. */
#define EGL_TOL 1

static void expect_backends_agree(const char *what, anet_render_desc d, const anet_draw_list *dl)
{
    unsigned char *a = draw_on("osmesa", d, dl);
    unsigned char *b = draw_on("egl", d, dl);
    size_t n = (size_t)d.width * d.height * 4, ndiff;
    int worst = image_diff(a, b, n, &ndiff);
    print_message("osmesa vs egl, %s: max difference %d/255, %zu of %zu bytes differ\n", what,
                  worst, ndiff, n);
    if (worst > EGL_TOL)
        fail_msg("%s: osmesa and egl differ by %d/255 in %zu bytes", what, worst, ndiff);
    free(a);
    free(b);
}

static void test_egl_matches_osmesa(void **state)
{
    (void)state;
    /* the small scene, with nodes, with and without MSAA */
    anet_render_desc d = scene_desc();
    d.node_radius = 2.5f;
    anet_draw_list dl = scene();
    expect_backends_agree("scene, 4 samples", d, &dl);
    d.samples = 1;
    expect_backends_agree("scene, 1 sample", d, &dl);

    /* shaded triangles (a linear field) under a link */
    static const double fv[] = {-1.0, 1.0, 1.0, -1.0};
    static const int fa[] = {0}, fb[] = {2};
    static const unsigned char fc[] = {ANET_LINK_PASSIVE};
    anet_draw_list fl = {4, RX, RY, 1, fa, fb, fc, 2, RF, fv, 1.0, NULL, NULL, 0.0};
    d = scene_desc();
    expect_backends_agree("triangles", d, &fl);

    /* many links at random angles and lengths, with nodes, on a larger
     * image */
    enum { N = 800, L = 1500, BW = 320, BH = 240 };
    static double x[N], y[N];
    static int a[L], b[L];
    static unsigned char cat[L];
    uint64_t s = 987654321;
    for (int i = 0; i < N; i++) {
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        x[i] = BW * (double)(s >> 11) / 9007199254740992.0;
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        y[i] = BH * (double)(s >> 11) / 9007199254740992.0;
    }
    for (int l = 0; l < L; l++) {
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        a[l] = (int)((s >> 33) % N);
        s = s * 6364136223846793005ULL + 1442695040888963407ULL;
        b[l] = (int)((s >> 33) % N);
        cat[l] = (unsigned char)(l % 3);
    }
    anet_draw_list big = {N, x, y, L, a, b, cat, 0, NULL, NULL, 0.0, NULL, NULL, 0.0};
    d = scene_desc();
    d.width = BW;
    d.height = BH;
    d.view[1] = BW;
    d.view[3] = BH;
    d.link_width = 1.5f;
    d.node_radius = 2.0f;
    expect_backends_agree("1500 random links, 800 nodes, 4 samples", d, &big);
    d.samples = 1;
    expect_backends_agree("1500 random links, 800 nodes, 1 sample", d, &big);
}

static void test_egl_info_names_llvmpipe(void **state)
{
    (void)state;
    anet_render_desc d = scene_desc();
    d.backend = "egl";
    anet_renderer *r = make(&d);
    const char *info = anet_renderer_info(r);
    print_message("egl renderer: %s\n", info);
    assert_non_null(strstr(info, "llvmpipe"));
    assert_non_null(strstr(info, "Core Profile"));
    anet_renderer_free(r);
}

static void test_egl_renderers_in_sequence(void **state)
{
    (void)state;
    renderers_in_sequence("egl");
    /* and again, now that the display was terminated with the last context */
    renderers_in_sequence("egl");
}

/* An OSMesa and an EGL renderer alive at once, drawn alternately: each draw
 * makes its own context current, whichever library made the last one. They
 * draw different images (nodes or none, two sizes), so a draw that went to
 * the other one's context would show. */
static void test_egl_beside_osmesa(void **state)
{
    (void)state;
    anet_draw_list dl = scene();
    anet_render_desc dosm = scene_desc();
    anet_render_desc degl = scene_desc();
    degl.node_radius = 2.5f;
    degl.width = 2 * W;
    degl.height = 2 * H;
    const size_t no = (size_t)W * H * 4, ne = no * 4;
    unsigned char *ref_osm = draw_on("osmesa", dosm, &dl);
    unsigned char *ref_egl = draw_on("egl", degl, &dl);

    for (int order = 0; order < 2; order++) {
        dosm.backend = "osmesa";
        degl.backend = "egl";
        anet_renderer *ro = make(&dosm);
        anet_renderer *re = make(&degl);
        for (int k = 0; k < 3; k++) {
            unsigned char *io = draw(ro, &dl, W, H);
            unsigned char *ie = draw(re, &dl, 2 * W, 2 * H);
            assert_memory_equal(io, ref_osm, no);
            assert_memory_equal(ie, ref_egl, ne);
            free(io);
            free(ie);
        }
        /* the other one freed first, then the survivor draws alone */
        if (order == 0) {
            anet_renderer_free(ro);
            unsigned char *ie = draw(re, &dl, 2 * W, 2 * H);
            assert_memory_equal(ie, ref_egl, ne);
            free(ie);
            anet_renderer_free(re);
        } else {
            anet_renderer_free(re);
            unsigned char *io = draw(ro, &dl, W, H);
            assert_memory_equal(io, ref_osm, no);
            free(io);
            anet_renderer_free(ro);
        }
    }
    free(ref_osm);
    free(ref_egl);
}

/* Failures are ANET_EIO naming the step and the EGL error, and leave the
 * backend usable: a context version no implementation has (through the
 * test hook) while another EGL renderer is alive, and a GALLIUM_DRIVER that
 * cannot start when the display has to be initialised anew. */
static void test_egl_errors(void **state)
{
    (void)state;
    anet_render_desc d = scene_desc();
    d.backend = "egl";
    anet_draw_list dl = scene();
    anet_renderer *alive = make(&d);
    unsigned char *before = draw(alive, &dl, W, H);

    anet_error err;
    anet_error_reset(&err);
    anet_glctx_egl_test_major = 9;
    assert_null(anet_renderer_alloc(&d, &err));
    anet_glctx_egl_test_major = 0;
    print_message("egl, GL 9.3: %s\n", err.text);
    assert_int_equal(err.status, ANET_EIO);
    assert_non_null(strstr(err.text, "no GL context (EGL)"));
    assert_non_null(strstr(err.text, "9.3 core-profile"));
    assert_non_null(strstr(err.text, "EGL_BAD_MATCH"));

    /* the failure did not take the display from the renderer alive */
    unsigned char *after = draw(alive, &dl, W, H);
    assert_memory_equal(before, after, (size_t)W * H * 4);
    free(after);
    anet_renderer_free(alive);

    const char *old = getenv("GALLIUM_DRIVER");
    char *saved = old != NULL ? strdup(old) : NULL;
    setenv("GALLIUM_DRIVER", "no-such-driver", 1);
    anet_error_reset(&err);
    assert_null(anet_renderer_alloc(&d, &err));
    if (saved != NULL)
        setenv("GALLIUM_DRIVER", saved, 1);
    else
        unsetenv("GALLIUM_DRIVER");
    free(saved);
    print_message("egl, bad GALLIUM_DRIVER: %s\n", err.text);
    assert_int_equal(err.status, ANET_EIO);
    assert_non_null(strstr(err.text, "no GL context (EGL)"));
    assert_non_null(strstr(err.text, "no-such-driver"));
    assert_non_null(strstr(err.text, "EGL_NOT_INITIALIZED"));

    anet_renderer *r = make(&d);
    after = draw(r, &dl, W, H);
    assert_memory_equal(before, after, (size_t)W * H * 4);
    free(after);
    free(before);
    anet_renderer_free(r);
}

/* Run in the --no-context process (MESA_GL_VERSION_OVERRIDE=3.0): Mesa's
 * EGL refuses the 3.3 core context, and says so. */
static void test_egl_no_context_is_an_error(void **state)
{
    (void)state;
    expect_no_context("egl", "no GL context (EGL)");
    expect_no_context("egl", "EGL_BAD_MATCH");
}

int main(int argc, char **argv)
{
    /* The EGL tests compare with OSMesa, which is llvmpipe; on a machine
     * with a GPU Mesa's EGL would pick that instead. */
    setenv("LIBGL_ALWAYS_SOFTWARE", "1", 0);
    if (argc > 1 && strcmp(argv[1], "--osmesa") == 0) {
        /* The OSMesa backend's own tests, and EGL against it: a build
         * without OSMesa cannot run them. ctest reports the test as skipped
         * on this line (tests/CMakeLists.txt, SKIP_REGULAR_EXPRESSION), and
         * the exit code is not 0, so it never reads as a pass. */
        if (anet_gl_osmesa_absent() != NULL) {
            printf("test_render --osmesa: skipped: this build of anet has no OSMesa (%s)\n",
                   anet_gl_osmesa_absent());
            return 77;
        }
        const struct CMUnitTest tests[] = {
            cmocka_unit_test(test_renderers_in_sequence),
            cmocka_unit_test(test_bad_gallium_driver_is_an_error),
            cmocka_unit_test(test_egl_matches_osmesa),
            cmocka_unit_test(test_egl_beside_osmesa),
        };
        return cmocka_run_group_tests(tests, NULL, NULL);
    }
    if (argc > 1 && strcmp(argv[1], "--no-context") == 0) {
        /* Read by Mesa once per process, before the first context. */
        setenv("MESA_GL_VERSION_OVERRIDE", "3.0", 1);
        const struct CMUnitTest tests[] = {
            cmocka_unit_test(test_no_context_is_an_error),
            cmocka_unit_test(test_egl_no_context_is_an_error),
        };
        return cmocka_run_group_tests(tests, NULL, NULL);
    }
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_picture_colours),
        cmocka_unit_test(test_scene_colours),
        cmocka_unit_test(test_nodes_drawn_over_links),
        cmocka_unit_test(test_aspect_ratio_kept),
        cmocka_unit_test(test_same_list_same_pixels),
        cmocka_unit_test(test_faces_show_the_colour_map),
        cmocka_unit_test(test_links_by_value),
        cmocka_unit_test(test_single_sample_matches_msaa),
        cmocka_unit_test(test_bad_input),
        cmocka_unit_test(test_lod_threshold),
        cmocka_unit_test(test_lod_coverage),
        cmocka_unit_test(test_lod_face_colours),
        cmocka_unit_test(test_lod_coarse),
        cmocka_unit_test(test_coloured_triangles),
        cmocka_unit_test(test_backends_of_this_build),
        cmocka_unit_test(test_info_and_default_view),
        cmocka_unit_test(test_egl_info_names_llvmpipe),
        cmocka_unit_test(test_egl_renderers_in_sequence),
        cmocka_unit_test(test_egl_errors),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
