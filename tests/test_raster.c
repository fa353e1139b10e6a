/* Heat maps on the CPU: colour maps (centre, ends, lightness), the lattice
 * heat map's pixel places (j = 0 at the bottom), NaN grey, the colour bar
 * and its ticks, FreeType text (measure, drawing only inside its box,
 * missing fonts), the range helper, and the composed image. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "core/error.h"
#include "render/colormap.h"
#include "render/raster.h"
#include "render/text.h"
#include "scene/scene.h" /* ANET_SCENE_DEFAULT_FONT */
#include "testutil.h"

/* ---- helpers ---- */

static double srgb_to_linear(double c)
{
    return c <= 0.04045 ? c / 12.92 : pow((c + 0.055) / 1.055, 2.4);
}

/* CIE L* (D65) of an sRGB colour in [0, 1]. */
static double lightness(const float rgb[3])
{
    double y = 0.2126 * srgb_to_linear(rgb[0]) + 0.7152 * srgb_to_linear(rgb[1]) +
               0.0722 * srgb_to_linear(rgb[2]);
    double f = y > 216.0 / 24389.0 ? cbrt(y) : (24389.0 / 27.0 * y + 16.0) / 116.0;
    return 116.0 * f - 16.0;
}

static const unsigned char *pixel(const unsigned char *rgba, int width, int x, int y)
{
    return rgba + 4 * ((size_t)y * (size_t)width + (size_t)x);
}

static int is_white(const unsigned char *p)
{
    return p[0] == 255 && p[1] == 255 && p[2] == 255;
}

static void assert_pixel(const unsigned char *rgba, int width, int x, int y,
                         const unsigned char rgb[3])
{
    const unsigned char *p = pixel(rgba, width, x, y);
    if (p[0] != rgb[0] || p[1] != rgb[1] || p[2] != rgb[2] || p[3] != 255)
        fail_msg("pixel (%d, %d) = %d %d %d %d, want %d %d %d 255", x, y, p[0], p[1], p[2], p[3],
                 rgb[0], rgb[1], rgb[2]);
}

static anet_text *open_default_font(int size)
{
    anet_error err;
    anet_error_reset(&err);
    anet_text *t = anet_text_alloc(ANET_SCENE_DEFAULT_FONT, size, &err);
    if (t == NULL)
        fail_msg("default font: %s", err.text);
    return t;
}

/* ---- colour maps ---- */

static void test_colormap_lookup(void **state)
{
    (void)state;
    assert_ptr_equal(anet_colormap_lookup(NULL), &anet_colormap_coolwarm);
    assert_ptr_equal(anet_colormap_lookup(""), &anet_colormap_coolwarm);
    assert_ptr_equal(anet_colormap_lookup("coolwarm"), &anet_colormap_coolwarm);
    assert_ptr_equal(anet_colormap_lookup("viridis"), &anet_colormap_viridis);
    assert_null(anet_colormap_lookup("jet"));
    int n = 0;
    while (anet_colormap_at(n) != NULL) {
        const anet_colormap *cm = anet_colormap_at(n);
        assert_ptr_equal(anet_colormap_lookup(cm->name), cm);
        assert_true(cm->n >= 2);
        assert_non_null(cm->source);
        for (int k = 0; k < cm->n; k++)
            for (int c = 0; c < 3; c++)
                assert_true(cm->rgb[k][c] >= 0.0f && cm->rgb[k][c] <= 1.0f);
        n++;
    }
    assert_int_equal(n, 2);
    assert_null(anet_colormap_at(-1));
    assert_int_equal(anet_colormap_coolwarm.n, 33);
    assert_int_equal(anet_colormap_viridis.n, 256);
}

static void test_coolwarm_centre_and_ends(void **state)
{
    (void)state;
    const anet_colormap *cm = anet_colormap_lookup("coolwarm");
    float c[3], lo[3], hi[3];
    for (double r = 0.5; r <= 8.0; r *= 4.0) {
        anet_colormap_symmetric(cm, 0.0, r, c);
        for (int k = 0; k < 3; k++)
            assert_true(c[k] > 0.85f);
        anet_colormap_symmetric(cm, -r, r, lo);
        assert_true(lo[2] > lo[0] + 0.3f); /* blue */
        anet_colormap_symmetric(cm, r, r, hi);
        assert_true(hi[0] > hi[2] + 0.3f); /* red */
        /* clamped outside the range, infinities at the ends */
        float out[3];
        anet_colormap_symmetric(cm, -10.0 * r, r, out);
        assert_memory_equal(out, lo, sizeof lo);
        anet_colormap_symmetric(cm, -INFINITY, r, out);
        assert_memory_equal(out, lo, sizeof lo);
        anet_colormap_symmetric(cm, 10.0 * r, r, out);
        assert_memory_equal(out, hi, sizeof hi);
        anet_colormap_symmetric(cm, INFINITY, r, out);
        assert_memory_equal(out, hi, sizeof hi);
    }
    /* the table's entries at the ends and the centre, exactly */
    anet_colormap_symmetric(cm, -1.0, 1.0, c);
    assert_memory_equal(c, cm->rgb[0], sizeof c);
    anet_colormap_symmetric(cm, 0.0, 1.0, c);
    assert_memory_equal(c, cm->rgb[16], sizeof c);
    anet_colormap_symmetric(cm, 1.0, 1.0, c);
    assert_memory_equal(c, cm->rgb[32], sizeof c);
    /* half way between two entries is their mean */
    anet_colormap_eval(cm, 0.5 / 32.0, c);
    for (int k = 0; k < 3; k++)
        assert_close(c[k], 0.5 * (cm->rgb[0][k] + cm->rgb[1][k]), 1e-6);
    /* NaN is the grey */
    unsigned char u[3];
    anet_colormap_symmetric_u8(cm, NAN, 1.0, u);
    assert_int_equal(u[0], ANET_COLORMAP_NAN_R);
    assert_int_equal(u[1], ANET_COLORMAP_NAN_G);
    assert_int_equal(u[2], ANET_COLORMAP_NAN_B);
    /* a bad range is taken as 1 */
    float a[3], b[3];
    anet_colormap_symmetric(cm, 0.5, 0.0, a);
    anet_colormap_symmetric(cm, 0.5, 1.0, b);
    assert_memory_equal(a, b, sizeof a);
}

static void test_coolwarm_lightness(void **state)
{
    (void)state;
    const anet_colormap *cm = anet_colormap_lookup("coolwarm");
    /* L* rises from each end to the centre, between entries too */
    const int n = 1024;
    float c[3];
    double prev = -1.0;
    for (int k = 0; k <= n / 2; k++) {
        anet_colormap_eval(cm, (double)k / n, c);
        double l = lightness(c);
        if (k > 0 && !(l > prev))
            fail_msg("L* not rising at t = %g: %g after %g", (double)k / n, l, prev);
        prev = l;
    }
    double centre = prev;
    for (int k = n / 2 + 1; k <= n; k++) {
        anet_colormap_eval(cm, (double)k / n, c);
        double l = lightness(c);
        if (!(l < prev))
            fail_msg("L* not falling at t = %g: %g after %g", (double)k / n, l, prev);
        prev = l;
    }
    anet_colormap_eval(cm, 0.0, c);
    double blue_end = lightness(c);
    assert_true(centre - blue_end > 40.0);
    assert_true(centre - prev > 40.0);
    assert_close(blue_end, prev, 1.0); /* both ends equally dark */
    assert_close(centre, 88.0, 1.0);
}

static void test_viridis(void **state)
{
    (void)state;
    const anet_colormap *cm = anet_colormap_lookup("viridis");
    float c[3];
    double prev = -1.0;
    for (int k = 0; k <= 1024; k++) {
        anet_colormap_eval(cm, k / 1024.0, c);
        double l = lightness(c);
        if (!(l > prev))
            fail_msg("viridis L* not rising at t = %g", k / 1024.0);
        prev = l;
    }
    anet_colormap_eval(cm, 0.0, c);
    assert_true(c[2] > c[1] && c[0] > c[1]); /* dark purple-blue */
    anet_colormap_eval(cm, 1.0, c);
    assert_true(c[0] > 0.9f && c[1] > 0.85f && c[2] < 0.2f); /* yellow */
}

/* ---- range helper and ticks ---- */

static void test_symmetric_range(void **state)
{
    (void)state;
    const double a[] = {1.0, -3.0, NAN, INFINITY, 2.0, -INFINITY};
    assert_close(anet_raster_symmetric_range(a, 6), 3.0, 0.0);
    const double b[] = {NAN, NAN};
    assert_close(anet_raster_symmetric_range(b, 2), 1.0, 0.0);
    const double z[] = {0.0, -0.0, 0.0};
    assert_close(anet_raster_symmetric_range(z, 3), 1.0, 0.0);
    assert_close(anet_raster_symmetric_range(a, 0), 1.0, 0.0);
    assert_close(anet_raster_symmetric_range(NULL, 5), 1.0, 0.0);
    const double c[] = {-1e-5, 2.5e-6};
    assert_close(anet_raster_symmetric_range(c, 2), 1e-5, 0.0);
}

static void check_ticks(double r, int max_side, double want_step, int want_n)
{
    double t[ANET_RASTER_MAX_TICKS], step = 0.0;
    int n = anet_raster_ticks(r, max_side, t, &step);
    if (fabs(step - want_step) > 1e-12 * want_step || n != want_n)
        fail_msg("ticks(%g, %d): step %g, %d ticks; want %g, %d", r, max_side, step, n, want_step,
                 want_n);
    assert_true(n % 2 == 1 && n <= ANET_RASTER_MAX_TICKS);
    assert_true(t[n / 2] == 0.0); /* 0 is always a tick, in the middle */
    for (int k = 0; k < n; k++) {
        assert_close(t[k], (k - n / 2) * step, 1e-12 * r);
        assert_true(fabs(t[k]) <= r * (1.0 + 1e-9));
        if (k > 0)
            assert_true(t[k] > t[k - 1]);
    }
    /* the step is 1, 2, 2.5 or 5 times a power of ten */
    double e = floor(log10(step) + 1e-9), m = step / pow(10.0, e);
    assert_true(fabs(m - 1) < 1e-9 || fabs(m - 2) < 1e-9 || fabs(m - 2.5) < 1e-9 ||
                fabs(m - 5) < 1e-9);
}

static void test_ticks(void **state)
{
    (void)state;
    check_ticks(1.0, 4, 0.25, 9);
    check_ticks(1.0, 2, 0.5, 5);
    check_ticks(3.7, 4, 1.0, 7);
    check_ticks(0.3, 4, 0.1, 7);
    check_ticks(2.594, 4, 1.0, 5);
    check_ticks(1e-3, 4, 2.5e-4, 9);
    check_ticks(12345.0, 3, 5000.0, 5);
    check_ticks(7.0, 1, 5.0, 3);
    check_ticks(0.9, 1, 0.5, 3);
    double t[ANET_RASTER_MAX_TICKS];
    assert_int_equal(anet_raster_ticks(0.0, 4, t, NULL), 0);
    assert_int_equal(anet_raster_ticks(NAN, 4, t, NULL), 0);
    assert_int_equal(anet_raster_ticks(INFINITY, 4, t, NULL), 0);

    char buf[64];
    anet_raster_format_tick(0.25, 0.25, buf, sizeof buf);
    assert_string_equal(buf, "0.25");
    anet_raster_format_tick(-1.0, 0.5, buf, sizeof buf);
    assert_string_equal(buf, "\xE2\x88\x92"
                             "1.0");
    anet_raster_format_tick(0.0, 0.5, buf, sizeof buf);
    assert_string_equal(buf, "0");
    anet_raster_format_tick(2.0, 1.0, buf, sizeof buf);
    assert_string_equal(buf, "2");
    anet_raster_format_tick(5.0, 2.5, buf, sizeof buf);
    assert_string_equal(buf, "5.0");
    anet_raster_format_tick(0.30000000000000004, 0.1, buf, sizeof buf);
    assert_string_equal(buf, "0.3");
    anet_raster_format_tick(-2000.0, 1000.0, buf, sizeof buf);
    assert_string_equal(buf, "\xE2\x88\x92"
                             "2000");
    anet_raster_format_tick(5e-7, 2.5e-7, buf, sizeof buf);
    assert_string_equal(buf, "5e-07");
}

/* ---- the lattice heat map ---- */

static void test_heatmap_lattice_places(void **state)
{
    (void)state;
    enum { ROWS = 3, COLS = 4, S = 5, W = COLS * S, H = ROWS * S };
    double v[ROWS * COLS];
    for (int n = 0; n < ROWS * COLS; n++)
        v[n] = 0.5;
    v[0 * COLS + 0] = -1.0; /* (i, j) = (0, 0): bottom left */
    v[2 * COLS + 3] = 1.0;  /* (3, 2): top right */
    v[1 * COLS + 1] = 0.0;  /* (1, 1) */
    v[0 * COLS + 2] = NAN;  /* (2, 0) */
    v[2 * COLS + 0] = -1.0; /* (0, 2): top left */
    unsigned char img[W * H * 4];
    memset(img, 7, sizeof img);
    const anet_colormap *cm = anet_colormap_lookup("coolwarm");
    anet_error err;
    anet_error_reset(&err);
    assert_int_equal(anet_raster_heatmap_lattice(img, 4 * W, ROWS, COLS, v, S, 1.0, cm, &err),
                     ANET_OK);

    unsigned char blue[3], white[3], red[3], grey[3] = {128, 128, 128}, half[3];
    for (int c = 0; c < 3; c++) {
        blue[c] = (unsigned char)lround(cm->rgb[0][c] * 255.0);
        white[c] = (unsigned char)lround(cm->rgb[16][c] * 255.0);
        red[c] = (unsigned char)lround(cm->rgb[32][c] * 255.0);
    }
    anet_colormap_symmetric_u8(cm, 0.5, 1.0, half);
    /* cell centres: column i * S + 2, row (ROWS - 1 - j) * S + 2 */
    assert_pixel(img, W, 0 * S + 2, 2 * S + 2, blue);  /* (0, 0) at the bottom */
    assert_pixel(img, W, 3 * S + 2, 0 * S + 2, red);   /* (3, 2) at the top */
    assert_pixel(img, W, 1 * S + 2, 1 * S + 2, white); /* (1, 1) in the middle */
    assert_pixel(img, W, 2 * S + 2, 2 * S + 2, grey);  /* NaN */
    assert_pixel(img, W, 0 * S + 2, 0 * S + 2, blue);  /* (0, 2) at the top */
    assert_pixel(img, W, 3 * S + 2, 2 * S + 2, half);  /* (3, 0) */
    /* every pixel of every cell has the cell's colour (and alpha 255) */
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++) {
            int i = x / S, j = ROWS - 1 - y / S;
            unsigned char want[3];
            anet_colormap_symmetric_u8(cm, v[j * COLS + i], 1.0, want);
            assert_pixel(img, W, x, y, want);
        }
    /* the NaN grey is none of the map's colours near it */
    assert_true(abs((int)white[0] - 128) > 60);

    /* a sub-rectangle of a larger image, with a stride: nothing outside written */
    enum { BW = 30, BH = 20 };
    unsigned char big[BW * BH * 4];
    memset(big, 7, sizeof big);
    assert_int_equal(anet_raster_heatmap_lattice(big + 4 * (2 * BW + 3), 4 * BW, ROWS, COLS, v, S,
                                                 1.0, cm, &err),
                     ANET_OK);
    for (int y = 0; y < BH; y++)
        for (int x = 0; x < BW; x++) {
            const unsigned char *p = pixel(big, BW, x, y);
            int inside = x >= 3 && x < 3 + W && y >= 2 && y < 2 + H;
            if (inside)
                assert_memory_equal(p, pixel(img, W, x - 3, y - 2), 4);
            else
                assert_true(p[0] == 7 && p[1] == 7 && p[2] == 7 && p[3] == 7);
        }
}

static void test_heatmap_lattice_errors(void **state)
{
    (void)state;
    double v[4] = {0, 0, 0, 0};
    unsigned char img[64];
    const anet_colormap *cm = anet_colormap_lookup(NULL);
    anet_error err;
    anet_error_reset(&err);
    assert_int_equal(anet_raster_heatmap_lattice(img, 8, 2, 2, v, 0, 1.0, cm, &err), ANET_EINPUT);
    anet_error_reset(&err);
    assert_int_equal(anet_raster_heatmap_lattice(img, 8, 2, 2, v, 1, 0.0, cm, &err), ANET_EINPUT);
    assert_non_null(strstr(err.text, "range"));
    anet_error_reset(&err);
    assert_int_equal(anet_raster_heatmap_lattice(img, 8, 2, 2, v, 1, NAN, cm, &err), ANET_EINPUT);
    anet_error_reset(&err);
    assert_int_equal(anet_raster_heatmap_lattice(img, 8, 0, 2, v, 1, 1.0, cm, &err), ANET_EINPUT);
    anet_error_reset(&err);
    assert_int_equal(anet_raster_heatmap_lattice(img, 4, 2, 2, v, 1, 1.0, cm, &err), ANET_EINPUT);
    assert_non_null(strstr(err.text, "stride"));
    anet_error_reset(&err);
    assert_int_equal(anet_raster_heatmap_lattice(img, 8, 2, 2, v, 10000, 1.0, cm, &err),
                     ANET_EINPUT);
    anet_error_reset(&err);
    assert_int_equal(anet_raster_heatmap_lattice(img, 8, 2, 2, NULL, 1, 1.0, cm, &err),
                     ANET_EINPUT);
    anet_error_reset(&err);
    assert_int_equal(anet_raster_heatmap_lattice(img, 8, 2, 2, v, 1, 1.0, NULL, &err), ANET_EINPUT);
}

/* ---- text ---- */

static void test_text_measure_and_draw_inside_box(void **state)
{
    (void)state;
    anet_text *t = open_default_font(16);
    assert_int_equal(anet_text_pixel_size(t), 16);
    assert_string_equal(anet_text_font_path(t), ANET_SCENE_DEFAULT_FONT);
    anet_error err;
    anet_error_reset(&err);
    const char *strings[] = {"Hello, sigma",
                             "t = 2000, f = 3",
                             "jgpqy|(){}",
                             "\xcf\x83_mean (K b\xc2\xb2)",
                             "\xE2\x88\x92"
                             "2.5",
                             "bad \xff\xc3 utf-8 \xed\xa0\x80!"};
    for (size_t s = 0; s < sizeof strings / sizeof strings[0]; s++) {
        anet_text_extent e;
        assert_int_equal(anet_text_measure(t, strings[s], &e, &err), ANET_OK);
        assert_true(e.width > 0 && e.height > 0);
        assert_int_equal(e.width, e.x1 - e.x0);
        assert_int_equal(e.height, e.ascent + e.descent);
        assert_true(e.ink_ascent > 0 && e.ink_ascent <= e.ascent);
        assert_true(e.advance > 0 && e.advance <= e.x1);

        enum { W = 300, H = 60 };
        static unsigned char img[W * H * 4];
        memset(img, 255, sizeof img);
        const int x = 20, y = 15;
        const unsigned char black[3] = {0, 0, 0};
        anet_text_extent d;
        assert_int_equal(anet_text_draw(t, img, W, H, 4 * W, x, y, ANET_TEXT_TOP_LEFT, black,
                                        strings[s], &d, &err),
                         ANET_OK);
        assert_memory_equal(&d, &e, sizeof d);
        assert_true(x + e.width <= W && y + e.height <= H);
        int changed = 0, dark = 0;
        for (int py = 0; py < H; py++)
            for (int px = 0; px < W; px++) {
                const unsigned char *p = pixel(img, W, px, py);
                if (is_white(p))
                    continue;
                int inside = px >= x && px < x + e.width && py >= y && py < y + e.height;
                if (!inside)
                    fail_msg("'%s': pixel (%d, %d) changed outside the box [%d, %d) x [%d, %d)",
                             strings[s], px, py, x, x + e.width, y, y + e.height);
                assert_int_equal(p[3], 255);
                assert_true(p[0] == p[1] && p[1] == p[2]); /* black over white: greys */
                changed++;
                dark += p[0] < 64;
            }
        assert_true(changed > 20);
        assert_true(dark > 5); /* solid strokes, not only edges */

        /* the baseline anchor draws the same pixels from the pen origin */
        static unsigned char img2[W * H * 4];
        memset(img2, 255, sizeof img2);
        assert_int_equal(anet_text_draw(t, img2, W, H, 4 * W, x - e.x0, y + e.ascent,
                                        ANET_TEXT_BASELINE, black, strings[s], NULL, &err),
                         ANET_OK);
        assert_memory_equal(img, img2, sizeof img);
    }

    /* longer strings measure wider; the empty string has a line but no width */
    anet_text_extent a, b, z;
    assert_int_equal(anet_text_measure(t, "1", &a, &err), ANET_OK);
    assert_int_equal(anet_text_measure(t, "1111", &b, &err), ANET_OK);
    assert_true(b.width > 3 * a.width);
    assert_int_equal(anet_text_measure(t, "", &z, &err), ANET_OK);
    assert_int_equal(z.width, 0);
    assert_int_equal(z.ink_ascent, 0);
    int asc, desc;
    anet_text_line(t, &asc, &desc);
    assert_int_equal(z.height, asc + desc);
    assert_true(asc > 10 && asc < 20 && desc > 0 && desc < 8);

    /* drawn partly or wholly outside the image: clipped, no crash */
    enum { SW = 40, SH = 12 };
    unsigned char small[SW * SH * 4];
    memset(small, 255, sizeof small);
    const unsigned char red[3] = {255, 0, 0};
    assert_int_equal(anet_text_draw(t, small, SW, SH, 4 * SW, -7, -5, ANET_TEXT_TOP_LEFT, red,
                                    "Clipped text", NULL, &err),
                     ANET_OK);
    assert_int_equal(anet_text_draw(t, small, SW, SH, 4 * SW, SW - 3, SH + 100, ANET_TEXT_BASELINE,
                                    red, "far away", NULL, &err),
                     ANET_OK);
    assert_int_equal(anet_text_draw(t, small, SW, SH, 4 * SW, -100000, -100000, ANET_TEXT_BASELINE,
                                    red, "far away", NULL, &err),
                     ANET_OK);

    /* coverage blending: over a black background white text makes greys */
    unsigned char bg[SW * SH * 4];
    memset(bg, 0, sizeof bg);
    for (int k = 0; k < SW * SH; k++)
        bg[4 * k + 3] = 255;
    const unsigned char white[3] = {255, 255, 255};
    assert_int_equal(
        anet_text_draw(t, bg, SW, SH, 4 * SW, 1, 0, ANET_TEXT_TOP_LEFT, white, "o", NULL, &err),
        ANET_OK);
    int partial = 0;
    for (int k = 0; k < SW * SH; k++)
        partial += bg[4 * k] > 0 && bg[4 * k] < 255;
    assert_true(partial > 0); /* anti-aliased edges */

    /* bad arguments */
    assert_int_equal(anet_text_draw(t, small, SW, SH, 4 * SW - 1, 0, 0, ANET_TEXT_TOP_LEFT, red,
                                    "x", NULL, &err),
                     ANET_EINPUT);
    anet_error_reset(&err);
    assert_int_equal(anet_text_measure(t, NULL, &a, &err), ANET_EINPUT);
    anet_text_free(t);
    anet_text_free(NULL);
}

static void test_text_missing_font(void **state)
{
    (void)state;
    anet_error err;
    anet_error_reset(&err);
    const char *path = "/nonexistent/anet-fonts/NoSuchFont.ttf";
    assert_null(anet_text_alloc(path, 14, &err));
    assert_int_equal(err.status, ANET_EIO);
    assert_non_null(strstr(err.text, "font '/nonexistent/anet-fonts/NoSuchFont.ttf'"));
    assert_non_null(strstr(err.text, "cannot open"));
    assert_non_null(strstr(err.text, "No such file"));

    /* a directory, an empty file and a file that is no font */
    anet_error_reset(&err);
    assert_null(anet_text_alloc("/tmp", 14, &err));
    assert_int_equal(err.status, ANET_EIO);
    assert_non_null(strstr(err.text, "font '/tmp'"));
    char tmpl[] = "/tmp/test_raster_XXXXXX";
    int fd = mkstemp(tmpl);
    assert_true(fd >= 0);
    anet_error_reset(&err);
    assert_null(anet_text_alloc(tmpl, 14, &err));
    assert_int_equal(err.status, ANET_EIO);
    assert_non_null(strstr(err.text, tmpl));
    assert_int_equal(write(fd, "not a font, just words\n", 23), 23);
    close(fd);
    anet_error_reset(&err);
    assert_null(anet_text_alloc(tmpl, 14, &err));
    assert_int_equal(err.status, ANET_EIO);
    assert_non_null(strstr(err.text, tmpl));
    assert_non_null(strstr(err.text, "not a font"));
    unlink(tmpl);

    /* bad sizes */
    anet_error_reset(&err);
    assert_null(anet_text_alloc(ANET_SCENE_DEFAULT_FONT, 0, &err));
    assert_int_equal(err.status, ANET_EINPUT);
    anet_error_reset(&err);
    assert_null(anet_text_alloc(ANET_SCENE_DEFAULT_FONT, 5000, &err));
    assert_int_equal(err.status, ANET_EINPUT);
    /* no font: the default is the scene's to give */
    anet_error_reset(&err);
    assert_null(anet_text_alloc(NULL, 14, &err));
    assert_string_equal(err.text, "no font file given");
    assert_null(anet_text_alloc("", 14, &err));
    assert_int_equal(err.status, ANET_EINPUT);

    /* the composed image passes the error on */
    double v[4] = {0, 1, 2, 3};
    anet_heatmap_desc d = {0};
    d.rows = 2;
    d.cols = 2;
    d.values = v;
    d.font = path;
    int w = -1, h = -1;
    anet_error_reset(&err);
    assert_null(anet_raster_heatmap_image(&d, &w, &h, NULL, &err));
    assert_int_equal(err.status, ANET_EIO);
    assert_non_null(strstr(err.text, path));
}

/* ---- colour bar and composed image ---- */

static void test_colorbar(void **state)
{
    (void)state;
    anet_text *t = open_default_font(14);
    anet_error err;
    anet_error_reset(&err);
    anet_colorbar_desc d = {0};
    d.bar_height = 200;
    d.units = "sigma_mean (K b^2)";
    anet_colorbar_layout l;
    assert_int_equal(anet_raster_colorbar_layout(&d, 2.0, t, &l, &err), ANET_OK);
    assert_int_equal(l.strip_w, 16);
    assert_int_equal(l.strip_h, 200);
    assert_true(l.n_ticks >= 3);
    enum { W = 200, H = 300 };
    static unsigned char img[W * H * 4];
    memset(img, 255, sizeof img);
    const int x0 = 5, y0 = 7;
    anet_colorbar_layout drawn;
    assert_int_equal(anet_raster_colorbar(img, W, H, 4 * W, x0, y0, &d, 2.0,
                                          anet_colormap_lookup(NULL), t, &drawn, &err),
                     ANET_OK);
    assert_memory_equal(&drawn, &l, sizeof l);
    assert_true(l.width <= W - x0 && l.height <= H - y0);
    /* nothing outside the box */
    for (int y = 0; y < H; y++)
        for (int x = 0; x < W; x++)
            if (x < x0 || y < y0 || x >= x0 + l.width || y >= y0 + l.height)
                assert_true(is_white(pixel(img, W, x, y)));
    /* the strip's rows are the map from +2 (top) to -2 (bottom) */
    for (int r = 0; r < l.strip_h; r++) {
        unsigned char want[3];
        anet_colormap_symmetric_u8(anet_colormap_lookup(NULL), 2.0 * (1 - 2.0 * (r + 0.5) / 200),
                                   2.0, want);
        assert_pixel(img, W, x0 + l.strip_x + 3, y0 + l.strip_y + r, want);
    }
    /* the units label lies above the strip */
    int units = 0;
    for (int y = y0; y < y0 + l.strip_y - 1; y++)
        for (int x = x0; x < x0 + l.width; x++)
            units += !is_white(pixel(img, W, x, y));
    assert_true(units > 30);

    anet_error_reset(&err);
    d.bar_height = 1;
    assert_int_equal(anet_raster_colorbar_layout(&d, 2.0, t, &l, &err), ANET_EINPUT);
    anet_error_reset(&err);
    d.bar_height = 100;
    assert_int_equal(anet_raster_colorbar_layout(&d, 0.0, t, &l, &err), ANET_EINPUT);
    anet_text_free(t);
}

/* The description of a lattice heat map of v (rows x cols) at scale, in
 * the default font, everything else at its default. */
static anet_heatmap_desc lattice_desc(int rows, int cols, const double *v, int scale)
{
    return (anet_heatmap_desc){
        .font = ANET_SCENE_DEFAULT_FONT, .rows = rows, .cols = cols, .values = v, .scale = scale};
}

static void test_heatmap_image(void **state)
{
    (void)state;
    enum { ROWS = 3, COLS = 4 };
    double v[ROWS * COLS];
    for (int n = 0; n < ROWS * COLS; n++)
        v[n] = 0.0;
    v[0] = -0.8; /* (0, 0) */
    v[11] = 2.0; /* (3, 2) */
    v[5] = NAN;  /* (1, 1) */
    anet_heatmap_desc d = lattice_desc(ROWS, COLS, v, 5);
    d.title = "t = 2000, f = 3";
    d.units = "sigma_mean (K b^2)";
    anet_error err;
    anet_error_reset(&err);
    int w = 0, h = 0;
    anet_heatmap_layout l;
    unsigned char *img = anet_raster_heatmap_image(&d, &w, &h, &l, &err);
    if (img == NULL)
        fail_msg("%s", err.text);
    assert_int_equal(w, l.width);
    assert_int_equal(h, l.height);
    assert_close(l.range, 2.0, 0.0); /* from the data */
    assert_int_equal(l.map_w, 20);
    assert_int_equal(l.map_h, 15);
    const anet_colormap *cm = anet_colormap_lookup("coolwarm");

    /* white, opaque background: corners and the margin */
    assert_true(is_white(pixel(img, w, 0, 0)) && is_white(pixel(img, w, w - 1, h - 1)));
    assert_true(is_white(pixel(img, w, 0, h - 1)) && is_white(pixel(img, w, w - 1, 0)));
    for (int k = 0; k < w * h; k++)
        assert_int_equal(img[4 * k + 3], 255);

    /* the map: cell centres, j = 0 at the bottom */
    unsigned char c[3];
    anet_colormap_symmetric_u8(cm, -0.8, 2.0, c);
    assert_pixel(img, w, l.map_x + 2, l.map_y + 2 * 5 + 2, c);
    anet_colormap_symmetric_u8(cm, 2.0, 2.0, c);
    assert_pixel(img, w, l.map_x + 3 * 5 + 2, l.map_y + 2, c);
    const unsigned char grey[3] = {128, 128, 128};
    assert_pixel(img, w, l.map_x + 1 * 5 + 2, l.map_y + 1 * 5 + 2, grey);
    anet_colormap_symmetric_u8(cm, 0.0, 2.0, c);
    assert_pixel(img, w, l.map_x + 2 * 5 + 2, l.map_y + 0 * 5 + 2, c);
    /* framed */
    assert_false(is_white(pixel(img, w, l.map_x - 1, l.map_y - 1)));
    assert_false(is_white(pixel(img, w, l.map_x + l.map_w, l.map_y + l.map_h)));

    /* the bar's middle column: blue at the bottom, red at the top, white between */
    int bx = l.bar_x + l.bar.strip_x + l.bar.strip_w / 2;
    int top = l.bar_y + l.bar.strip_y, bottom = top + l.bar.strip_h - 1;
    const unsigned char *p = pixel(img, w, bx, bottom);
    assert_true(p[2] > p[0] + 80);
    p = pixel(img, w, bx, top);
    assert_true(p[0] > p[2] + 80);
    p = pixel(img, w, bx, (top + bottom) / 2);
    assert_true(p[0] > 216 && p[1] > 216 && p[2] > 216);
    /* the bar's end rows show the values at their centres, next to the map's
     * ends; its top meets the map's top */
    int sh = l.bar.strip_h;
    unsigned char end[3], row[3];
    anet_colormap_symmetric_u8(cm, 2.0 * (1.0 - 1.0 / sh), 2.0, row);
    assert_pixel(img, w, bx, top, row);
    anet_colormap_symmetric_u8(cm, 2.0, 2.0, end);
    for (int k = 0; k < 3; k++)
        assert_true(abs(row[k] - end[k]) <= 6);
    anet_colormap_symmetric_u8(cm, -2.0 * (1.0 - 1.0 / sh), 2.0, row);
    assert_pixel(img, w, bx, bottom, row);
    anet_colormap_symmetric_u8(cm, -2.0, 2.0, end);
    for (int k = 0; k < 3; k++)
        assert_true(abs(row[k] - end[k]) <= 6);
    assert_int_equal(top, l.map_y);
    assert_true(l.bar.strip_h >= 160); /* small maps get a readable bar */
    assert_true(l.bar_x + l.bar.strip_x > l.map_x + l.map_w);

    /* ticks: -2 .. 2 including 0, a dark mark and a label beside each */
    assert_true(l.bar.n_ticks >= 3);
    int zero = 0;
    for (int k = 0; k < l.bar.n_ticks; k++) {
        double tv = l.bar.tick_value[k];
        zero += tv == 0.0;
        assert_true(fabs(tv) <= 2.0 + 1e-12);
        if (k > 0)
            assert_true(l.bar.tick_y[k] < l.bar.tick_y[k - 1]); /* larger values higher */
        int ty = l.bar_y + l.bar.tick_y[k];
        p = pixel(img, w, l.bar_x + l.bar.strip_x + l.bar.strip_w + 2, ty);
        assert_true(p[0] < 100 && p[1] < 100 && p[2] < 100);
        int ink = 0;
        for (int y = ty - 6; y <= ty + 6; y++)
            for (int x = l.bar_x + l.bar.label_x; x < l.bar_x + l.bar.width; x++)
                ink += !is_white(pixel(img, w, x, y));
        if (ink < 10)
            fail_msg("tick %g: no label beside it (%d pixels)", tv, ink);
    }
    assert_int_equal(zero, 1);
    assert_close(l.bar.tick_value[0], -2.0, 1e-12);
    assert_close(l.bar.tick_value[l.bar.n_ticks - 1], 2.0, 1e-12);
    /* the 0 tick sits at the strip's middle */
    assert_true(abs(l.bar.tick_y[l.bar.n_ticks / 2] - (l.bar.strip_y + l.bar.strip_h / 2)) <= 1);

    /* the title is drawn above the map and the bar (whose units label
     * starts at bar_y) */
    int title = 0;
    assert_true(l.title_y > 0 && l.title_y < l.bar_y);
    for (int y = 0; y < l.bar_y; y++)
        for (int x = 0; x < w; x++)
            title += !is_white(pixel(img, w, x, y));
    assert_true(title > 30);
    free(img);

    /* a given range, another map, no title or units */
    d.range = 4.0;
    d.colormap = "viridis";
    d.title = NULL;
    d.units = NULL;
    img = anet_raster_heatmap_image(&d, &w, &h, &l, &err);
    assert_non_null(img);
    assert_close(l.range, 4.0, 0.0);
    anet_colormap_symmetric_u8(anet_colormap_lookup("viridis"), 2.0, 4.0, c);
    assert_pixel(img, w, l.map_x + 3 * 5 + 2, l.map_y + 2, c);
    free(img);

    /* errors */
    d.colormap = "rainbow";
    anet_error_reset(&err);
    assert_null(anet_raster_heatmap_image(&d, &w, &h, NULL, &err));
    assert_int_equal(err.status, ANET_EINPUT);
    assert_non_null(strstr(err.text, "rainbow"));
    assert_non_null(strstr(err.text, "coolwarm"));
    d.colormap = NULL;
    d.range = -1.0;
    anet_error_reset(&err);
    assert_null(anet_raster_heatmap_image(&d, &w, &h, NULL, &err));
    assert_int_equal(err.status, ANET_EINPUT);
    d.range = 0.0;
    d.scale = 8000;
    anet_error_reset(&err);
    assert_null(anet_raster_heatmap_image(&d, &w, &h, NULL, &err));
    assert_int_equal(err.status, ANET_EINPUT);
    d.scale = 1;
    d.margin = 1;
    anet_error_reset(&err);
    assert_null(anet_raster_heatmap_image(&d, &w, &h, NULL, &err));
    assert_int_equal(err.status, ANET_EINPUT);
    d.margin = 0;
    d.values = NULL;
    anet_error_reset(&err);
    assert_null(anet_raster_heatmap_image(&d, &w, &h, NULL, &err));
    assert_int_equal(err.status, ANET_EINPUT);
}

/* A 50 x 50 lattice at scale 8 (the study's figure size), all NaN but one
 * row: the composed image is built and the range comes from the finite
 * values. */
static void test_heatmap_image_large(void **state)
{
    (void)state;
    enum { N = 50 };
    static double v[N * N];
    for (int n = 0; n < N * N; n++)
        v[n] = n / N == 10 ? (n % N - 24.5) / 10.0 : NAN;
    anet_heatmap_desc d = lattice_desc(N, N, v, 8);
    d.units = "\xcf\x83_mean (K b\xc2\xb2)";
    anet_error err;
    anet_error_reset(&err);
    int w, h;
    anet_heatmap_layout l;
    unsigned char *img = anet_raster_heatmap_image(&d, &w, &h, &l, &err);
    if (img == NULL)
        fail_msg("%s", err.text);
    assert_close(l.range, 2.45, 1e-12);
    assert_int_equal(l.map_w, 400);
    assert_int_equal(l.bar.strip_h, 400);
    /* row j = 10 is the 11th band from the bottom */
    int y = l.map_y + (N - 1 - 10) * 8 + 4;
    const unsigned char *p = pixel(img, w, l.map_x + 4, y);
    assert_true(p[2] > p[0] + 80); /* (0, 10): -2.45, blue */
    p = pixel(img, w, l.map_x + 49 * 8 + 4, y);
    assert_true(p[0] > p[2] + 80); /* (49, 10): +2.45, red */
    const unsigned char grey[3] = {128, 128, 128};
    assert_pixel(img, w, l.map_x + 4, y - 8, grey);
    free(img);
}

/* The "auto" lattice scale, from its documented rule: ceil(400 / n) with
 * n = max(rows, cols), at least 8, at most 64, and no more than
 * floor(8192 / n) (at least 1). */
static void test_lattice_scale(void **state)
{
    (void)state;
    const struct {
        int rows, cols, scale;
    } want[] = {
        {12, 12, 34},   /* ceil(33.3): 408 px */
        {50, 50, 8},    /* ceil(8) = 8: 400 px, the study's figure */
        {100, 100, 8},  /* 4 < 8: the floor */
        {3, 3, 64},     /* 134 > 64: the ceiling */
        {1, 2, 64},     /* the smallest sheet */
        {12, 40, 10},   /* the longer side decides */
        {30, 7, 14},    /* ceil(13.3) */
        {1024, 4, 8},   /* 8192 px: still 8 */
        {2000, 2000, 4} /* floor(8192 / 2000) */
    };
    for (size_t k = 0; k < sizeof want / sizeof want[0]; k++) {
        int s = anet_raster_lattice_scale(want[k].rows, want[k].cols);
        int n = want[k].rows > want[k].cols ? want[k].rows : want[k].cols;
        print_message("%d x %d: scale %d, %d px across\n", want[k].rows, want[k].cols, s, s * n);
        assert_int_equal(s, want[k].scale);
    }
}

/* The axes of a lattice map (docs/rendering.md "Axes"): ticks of 4 ink
 * pixels outwards from the frame at the centres of every step-th cell,
 * step the smallest of 1, 2, 5 x 10^k whose labels are at least 2.5 em
 * apart (at 14 px: 35 px); labels under and beside them; the map moves
 * right by the room the j labels take, and the image grows. */
static void test_heatmap_axes(void **state)
{
    (void)state;
    enum { ROWS = 12, COLS = 30 };
    static double v[ROWS * COLS];
    for (int n = 0; n < ROWS * COLS; n++)
        v[n] = (n % COLS) - 14.5;
    anet_heatmap_desc d = lattice_desc(ROWS, COLS, v, 8);
    anet_error err;
    anet_error_reset(&err);
    int w0, h0, w, h;
    anet_heatmap_layout l0, l;
    unsigned char *bare = anet_raster_heatmap_image(&d, &w0, &h0, &l0, &err);
    d.axes = 1;
    unsigned char *img = anet_raster_heatmap_image(&d, &w, &h, &l, &err);
    assert_non_null(bare);
    assert_non_null(img);
    assert_int_equal(l0.step_i, 0);
    /* at 8 px a cell: 5 cells = 40 px >= 35 for i ("29" is narrower than
     * 1.5 em) and j */
    assert_int_equal(l.step_i, 5);
    assert_int_equal(l.step_j, 5);
    assert_true(l.map_x > l0.map_x && w > w0 && h >= h0);
    assert_int_equal(l.map_y, l0.map_y);
    static const unsigned char ink[3] = {34, 34, 34};
    int below = l.map_y + l.map_h + 1, left = l.map_x - 2;
    for (int i = 0; i < COLS; i++) {
        int x = l.map_x + i * 8 + 4, tick = 1;
        for (int r = 0; r < 4; r++)
            tick &= memcmp(pixel(img, w, x, below + r), ink, 3) == 0;
        assert_int_equal(tick, i % 5 == 0);
        assert_true(is_white(pixel(img, w, x, below + 4))); /* 4 long, then a gap */
    }
    for (int j = 0; j < ROWS; j++) {
        int y = l.map_y + (ROWS - 1 - j) * 8 + 4, tick = 1;
        for (int c = 0; c < 4; c++)
            tick &= memcmp(pixel(img, w, left - c, y), ink, 3) == 0;
        assert_int_equal(tick, j % 5 == 0);
    }
    /* the map's cells are the same as without axes */
    for (int y = 0; y < l.map_h; y++)
        assert_int_equal(memcmp(pixel(img, w, l.map_x, l.map_y + y),
                                pixel(bare, w0, l0.map_x, l0.map_y + y), 4 * (size_t)l.map_w),
                         0);
    /* labels under the ticks: ink in the rows below them, none without axes */
    int ink_below = 0, ink_below0 = 0;
    for (int y = below + 4; y < h; y++)
        for (int x = l.map_x - 8; x < l.map_x + l.map_w + 8; x++)
            ink_below += !is_white(pixel(img, w, x, y));
    for (int y = l0.map_y + l0.map_h + 1; y < h0; y++)
        for (int x = 0; x < l0.map_x + l0.map_w + 8; x++)
            ink_below0 += !is_white(pixel(bare, w0, x, y));
    assert_true(ink_below > 100);
    assert_int_equal(ink_below0, 0);
    free(bare);
    free(img);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_colormap_lookup),
        cmocka_unit_test(test_coolwarm_centre_and_ends),
        cmocka_unit_test(test_coolwarm_lightness),
        cmocka_unit_test(test_viridis),
        cmocka_unit_test(test_symmetric_range),
        cmocka_unit_test(test_ticks),
        cmocka_unit_test(test_heatmap_lattice_places),
        cmocka_unit_test(test_heatmap_lattice_errors),
        cmocka_unit_test(test_text_measure_and_draw_inside_box),
        cmocka_unit_test(test_text_missing_font),
        cmocka_unit_test(test_colorbar),
        cmocka_unit_test(test_heatmap_image),
        cmocka_unit_test(test_heatmap_image_large),
        cmocka_unit_test(test_lattice_scale),
        cmocka_unit_test(test_heatmap_axes),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
