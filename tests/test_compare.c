/* Perceptual image comparison: identical images, one changed pixel, the diff
 * image, compositing over white, the threshold's ends, anti-aliased lines
 * moved slightly or by one whole pixel across themselves (AA, not
 * differences; exact counts), moved 3 and 5
 * pixels or recoloured (differences), RMSE and PSNR against values worked
 * out by hand, and bad arguments. The pixelmatch rule: a line moved one
 * pixel (counted, as pixelmatch counts it), the first of tied neighbours,
 * the checkerboard, and the default rule forgiving a superset of it.
 *
 * The lines are drawn here with exact coverage (strip_coverage), so the
 * counts do not depend on any rasteriser. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "compare/compare.h"
#include "core/error.h"
#include "core/status.h"
#include "testutil.h"

/* ---- helpers ---- */

static unsigned char *alloc_image(int w, int h)
{
    unsigned char *img = malloc((size_t)w * (size_t)h * 4);
    assert_non_null(img);
    return img;
}

static void fill(unsigned char *img, int w, int h, int r, int g, int b, int a)
{
    for (size_t i = 0; i < (size_t)w * (size_t)h; i++) {
        img[4 * i] = (unsigned char)r;
        img[4 * i + 1] = (unsigned char)g;
        img[4 * i + 2] = (unsigned char)b;
        img[4 * i + 3] = (unsigned char)a;
    }
}

static unsigned char *pixel(unsigned char *img, int w, int x, int y)
{
    return img + 4 * ((size_t)y * (size_t)w + (size_t)x);
}

static void compare_with(const unsigned char *a, const unsigned char *b, int w, int h,
                         const anet_compare_opts *o, anet_compare_result *res, unsigned char *diff)
{
    anet_error err;
    anet_error_reset(&err);
    int rc = anet_compare_images(a, b, w, h, o, res, diff, &err);
    if (rc != ANET_OK)
        fail_msg("compare: %s", err.text);
}

static void compare_ok(const unsigned char *a, const unsigned char *b, int w, int h, int detect_aa,
                       anet_compare_result *res, unsigned char *diff)
{
    anet_compare_opts o = anet_compare_defaults();
    o.detect_aa = detect_aa;
    compare_with(a, b, w, h, &o, res, diff);
}

/* The pixelmatch rule, detection on. */
static void compare_pixelmatch(const unsigned char *a, const unsigned char *b, int w, int h,
                               anet_compare_result *res, unsigned char *diff)
{
    anet_compare_opts o = anet_compare_defaults();
    o.rule = ANET_COMPARE_RULE_PIXELMATCH;
    compare_with(a, b, w, h, &o, res, diff);
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Area of the unit pixel [x, x+1] x [r, r+1] inside the strip
 * |y - (y0 + s t)| <= h. The covered height of the column at t,
 * clamp(y0 + s t + h, r, r+1) - clamp(y0 + s t - h, r, r+1), is piecewise
 * linear in t with kinks where a strip edge crosses y = r or y = r + 1, so
 * the trapezoid rule between consecutive kinks integrates it exactly. */
static double strip_coverage(double y0, double s, double h, int x, int r)
{
    double t[6];
    int n = 0;
    t[n++] = x;
    if (s != 0.0) {
        const double v[4] = {r - h, r + 1 - h, r + h, r + 1 + h};
        for (int k = 0; k < 4; k++) {
            double tk = (v[k] - y0) / s;
            if (tk > x && tk < x + 1)
                t[n++] = tk;
        }
    }
    t[n++] = x + 1;
    qsort(t, (size_t)n, sizeof t[0], cmp_double);
    double area = 0.0;
    for (int k = 0; k + 1 < n; k++) {
        double f[2];
        for (int e = 0; e < 2; e++) {
            double c = y0 + s * t[k + e];
            double top = fmin(fmax(c + h, r), r + 1), bottom = fmin(fmax(c - h, r), r + 1);
            f[e] = top - bottom;
        }
        area += 0.5 * (f[0] + f[1]) * (t[k + 1] - t[k]);
    }
    return area;
}

/* A w x h white image with a line 2 px wide (measured across it) of colour
 * rgb, centre line y = y0 + s x, from column x_from to column x_to - 1
 * (square ends cut along the columns). Each pixel gets the colour blended
 * over white by its exact coverage, rounded to bytes, opaque. */
static unsigned char *line_image(int w, int h, double y0, double s, int x_from, int x_to,
                                 const unsigned char rgb[3])
{
    unsigned char *img = alloc_image(w, h);
    fill(img, w, h, 255, 255, 255, 255);
    double half = sqrt(1.0 + s * s); /* vertical half-height of a strip 2 wide */
    for (int x = x_from; x < x_to; x++)
        for (int r = 0; r < h; r++) {
            double cov = strip_coverage(y0, s, half, x, r);
            if (cov <= 0.0)
                continue;
            unsigned char *p = pixel(img, w, x, r);
            for (int c = 0; c < 3; c++)
                p[c] = (unsigned char)lround(255.0 * (1.0 - cov) + rgb[c] * cov);
        }
    return img;
}

static const unsigned char BLUE[3] = {31, 89, 217};
static const unsigned char RED[3] = {214, 39, 40};

/* Y of YIQ as pixelmatch weighs it, for expected diff-image greys. */
static double luma(const unsigned char rgb[3])
{
    return rgb[0] * 0.29889531 + rgb[1] * 0.58662247 + rgb[2] * 0.11448223;
}

/* Counts of diff-image pixels that are pure red, pure yellow, or neither. */
static void count_marks(const unsigned char *diff, int w, int h, int *red, int *yellow)
{
    *red = *yellow = 0;
    for (size_t i = 0; i < (size_t)w * (size_t)h; i++) {
        const unsigned char *p = diff + 4 * i;
        assert_int_equal(p[3], 255);
        *red += p[0] == 255 && p[1] == 0 && p[2] == 0;
        *yellow += p[0] == 255 && p[1] == 255 && p[2] == 0;
    }
}

/* The test lines: 96 x 64 images; a shallow line across the whole width
 * (no ends inside the image), and a 45-degree diagonal with square ends. */
enum { W = 96, H = 64 };
#define SHALLOW_Y0    20.3
#define SHALLOW_SLOPE 0.23

static unsigned char *shallow_line(double dy, int dx, const unsigned char rgb[3])
{
    /* Moving the line dx pixels to the right is the same strip with its
     * centre line lowered by slope * dx at every column. */
    return line_image(W, H, SHALLOW_Y0 + dy - SHALLOW_SLOPE * dx, SHALLOW_SLOPE, 0, W, rgb);
}

/* ---- tests ---- */

static void test_defaults(void **state)
{
    (void)state;
    anet_compare_opts o = anet_compare_defaults();
    assert_true(o.threshold == 0.1);
    assert_int_equal(o.detect_aa, 1);
    assert_int_equal(o.rule, ANET_COMPARE_RULE_ANET);
    assert_int_equal(o.blend, ANET_COMPARE_BLEND_WHITE);
    assert_string_equal(anet_compare_rule_name(ANET_COMPARE_RULE_PIXELMATCH), "pixelmatch");
    assert_string_equal(anet_compare_blend_name(ANET_COMPARE_BLEND_CHECKERBOARD), "checkerboard");
    assert_null(anet_compare_rule_name((anet_compare_rule)7));
    char how[160];
    anet_compare_describe(&o, how, sizeof how);
    assert_string_equal(how, "threshold 0.1, anti-aliasing detected");
    o.rule = ANET_COMPARE_RULE_PIXELMATCH;
    o.blend = ANET_COMPARE_BLEND_CHECKERBOARD;
    anet_compare_describe(&o, how, sizeof how);
    assert_string_equal(how, "threshold 0.1, anti-aliasing detected by pixelmatch's rule, "
                             "semi-transparent pixels over a checkerboard");
    o.detect_aa = 0;
    anet_compare_describe(&o, how, sizeof how);
    assert_string_equal(how, "threshold 0.1, anti-aliasing counted, semi-transparent pixels over "
                             "a checkerboard");
}

static void test_identical(void **state)
{
    (void)state;
    unsigned char *a = shallow_line(0, 0, BLUE);
    unsigned char *diff = alloc_image(W, H);
    anet_compare_result r;
    for (int aa = 0; aa <= 1; aa++) {
        memset(diff, 7, (size_t)W * H * 4);
        compare_ok(a, a, W, H, aa, &r, diff);
        assert_int_equal(r.width, W);
        assert_int_equal(r.height, H);
        assert_int_equal(r.n_pixels, W * H);
        assert_int_equal(r.n_diff, 0);
        assert_int_equal(r.n_aa, 0);
        assert_true(r.diff_fraction == 0.0);
        assert_int_equal(r.max_channel_diff, 0);
        assert_true(r.rmse == 0.0);
        assert_true(isinf(r.psnr) && r.psnr > 0);
        /* Every diff pixel is the expected one's grey faded towards white:
         * white stays 255, the line's solid blue becomes
         * 255 - 0.1 (255 - Y(blue)). */
        int red, yellow;
        count_marks(diff, W, H, &red, &yellow);
        assert_int_equal(red, 0);
        assert_int_equal(yellow, 0);
        long blue_grey = lround(255.0 - 0.1 * (255.0 - luma(BLUE)));
        assert_int_equal(blue_grey, 238);
        int n_blue = 0;
        for (size_t i = 0; i < (size_t)W * H; i++) {
            const unsigned char *p = a + 4 * i, *d = diff + 4 * i;
            assert_true(d[0] == d[1] && d[1] == d[2]);
            if (p[0] == 255 && p[1] == 255 && p[2] == 255)
                assert_int_equal(d[0], 255);
            if (p[0] == BLUE[0] && p[1] == BLUE[1] && p[2] == BLUE[2]) {
                assert_int_equal(d[0], blue_grey);
                n_blue++;
            }
        }
        assert_true(n_blue > W / 2); /* the line has a solid core */
    }
    free(diff);
    free(a);
}

static void test_one_pixel(void **state)
{
    (void)state;
    const int w = 64, h = 48, px = 20, py = 13;
    unsigned char *a = alloc_image(w, h), *b = alloc_image(w, h), *diff = alloc_image(w, h);
    fill(a, w, h, 255, 255, 255, 255);
    fill(b, w, h, 255, 255, 255, 255);
    unsigned char *p = pixel(b, w, px, py);
    p[1] = p[2] = 0; /* pure red */
    for (int aa = 0; aa <= 1; aa++) {
        anet_compare_result r;
        memset(diff, 0, (size_t)w * h * 4);
        compare_ok(a, b, w, h, aa, &r, diff);
        /* A lone red dot among white has no darker neighbour, so it is
         * never anti-aliasing. */
        assert_int_equal(r.n_diff, 1);
        assert_int_equal(r.n_aa, 0);
        assert_close(r.diff_fraction, 1.0 / (w * h), 1e-15);
        assert_int_equal(r.max_channel_diff, 255);
        assert_close(r.rmse, sqrt(2.0 * 255 * 255 / (3.0 * w * h)), 1e-9);
        for (int y = 0; y < h; y++)
            for (int x = 0; x < w; x++) {
                const unsigned char *d = pixel(diff, w, x, y);
                int want_g = x == px && y == py ? 0 : 255;
                if (d[0] != 255 || d[1] != want_g || d[2] != want_g || d[3] != 255)
                    fail_msg("diff (%d, %d) = %d %d %d %d", x, y, d[0], d[1], d[2], d[3]);
            }
    }
    free(diff);
    free(a);
    free(b);
}

/* The colour test is on the composite over white; the byte statistics are
 * on the raw bytes. */
static void test_alpha_over_white(void **state)
{
    (void)state;
    const int w = 8, h = 8;
    unsigned char *a = alloc_image(w, h), *b = alloc_image(w, h);
    fill(a, w, h, 255, 255, 255, 255);
    fill(b, w, h, 0, 0, 0, 0); /* transparent black looks white */
    anet_compare_result r;
    compare_ok(a, b, w, h, 0, &r, NULL);
    assert_int_equal(r.n_diff, 0);
    assert_int_equal(r.max_channel_diff, 255);
    assert_close(r.rmse, 255.0, 1e-9);
    /* Half-transparent black over white is mid grey (127.5): a real
     * difference, but equal to an opaque grey of about that value. */
    fill(b, w, h, 0, 0, 0, 128);
    compare_ok(a, b, w, h, 0, &r, NULL);
    assert_int_equal(r.n_diff, w * h);
    fill(a, w, h, 127, 127, 127, 255);
    compare_ok(a, b, w, h, 0, &r, NULL);
    assert_int_equal(r.n_diff, 0);
    free(a);
    free(b);
}

/* Threshold 0 flags any change of colour, 1 nothing: the largest
 * possible distance, red against cyan (35214.7), is not over 35215. */
static void test_threshold_ends(void **state)
{
    (void)state;
    const int w = 5, h = 4;
    unsigned char *a = alloc_image(w, h), *b = alloc_image(w, h);
    fill(a, w, h, 255, 255, 255, 255);
    fill(b, w, h, 255, 255, 255, 255);
    pixel(b, w, 2, 1)[2] = 254;
    anet_compare_opts o = {.threshold = 0.0, .detect_aa = 0};
    anet_compare_result r;
    anet_error err;
    anet_error_reset(&err);
    assert_int_equal(anet_compare_images(a, b, w, h, &o, &r, NULL, &err), ANET_OK);
    assert_int_equal(r.n_diff, 1);
    assert_int_equal(r.max_channel_diff, 1);
    o.threshold = 0.1; /* a step of 1/255 in blue is far under 0.1 */
    assert_int_equal(anet_compare_images(a, b, w, h, &o, &r, NULL, &err), ANET_OK);
    assert_int_equal(r.n_diff, 0);
    fill(a, w, h, 255, 0, 0, 255);
    fill(b, w, h, 0, 255, 255, 255);
    o.threshold = 1.0;
    assert_int_equal(anet_compare_images(a, b, w, h, &o, &r, NULL, &err), ANET_OK);
    assert_int_equal(r.n_diff, 0);
    assert_int_equal(r.n_aa, 0);
    o.threshold = 0.999; /* 35215 * 0.998 = 35144.6 */
    assert_int_equal(anet_compare_images(a, b, w, h, &o, &r, NULL, &err), ANET_OK);
    assert_int_equal(r.n_diff, w * h);
    /* opts NULL: the defaults */
    assert_int_equal(anet_compare_images(a, b, w, h, NULL, &r, NULL, &err), ANET_OK);
    assert_int_equal(r.n_diff, w * h);
    free(a);
    free(b);
}

/* The default threshold's boundary, computed here from pixelmatch's
 * published YIQ weights (docs/ci.md: threshold 0.1, a pixel differs when
 * its weighted YIQ distance exceeds 0.1^2 x 35215 = 352.15): one pixel of
 * a white image made darker in one channel, or in all three, by the
 * largest step still under the boundary is not counted, and by one more
 * step it is, under the default options (detection on: a lone pixel on
 * white is no anti-aliasing). */
static double doc_yiq_delta(double dr, double dg, double db)
{
    double y = 0.29889531 * dr + 0.58662247 * dg + 0.11448223 * db;
    double i = 0.59597799 * dr - 0.27417610 * dg - 0.32180189 * db;
    double q = 0.21147017 * dr - 0.52261711 * dg + 0.31114694 * db;
    return 0.5053 * y * y + 0.299 * i * i + 0.1957 * q * q;
}

static void test_default_threshold_boundary(void **state)
{
    (void)state;
    const int w = 7, h = 7;
    const double bound = 0.1 * 0.1 * 35215.0;
    static const int dirs[4][3] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {1, 1, 1}};
    unsigned char *a = alloc_image(w, h), *b = alloc_image(w, h);
    fill(a, w, h, 255, 255, 255, 255);
    for (int k = 0; k < 4; k++) {
        const int *u = dirs[k];
        int step = 0; /* the largest step under the boundary */
        while (doc_yiq_delta(u[0] * (step + 1.0), u[1] * (step + 1.0), u[2] * (step + 1.0)) <=
               bound)
            step++;
        assert_true(step > 0 && step < 255);
        for (int extra = 0; extra <= 1; extra++) {
            fill(b, w, h, 255, 255, 255, 255);
            unsigned char *p = pixel(b, w, 3, 3);
            for (int c = 0; c < 3; c++)
                p[c] = (unsigned char)(255 - u[c] * (step + extra));
            anet_compare_result r;
            anet_error err;
            anet_error_reset(&err);
            assert_int_equal(anet_compare_images(a, b, w, h, NULL, &r, NULL, &err), ANET_OK);
            print_message(
                "direction (%d, %d, %d), step %d: distance %.2f against %.2f, %ld "
                "counted\n",
                u[0], u[1], u[2], step + extra,
                doc_yiq_delta(u[0] * (step + extra), u[1] * (step + extra), u[2] * (step + extra)),
                bound, (long)r.n_diff);
            assert_int_equal(r.n_diff, extra);
            assert_int_equal(r.n_aa, 0);
        }
    }
    free(a);
    free(b);
}

/* Test 3. The shallow line moved one pixel to the right: at each column the
 * line is 0.23 px lower, the kind of change a different rasteriser makes.
 * Only edge pixels change, each next to the white background that both
 * images share, so with detection on they are anti-aliasing (one exception
 * allowed at the image border, below). The same holds for the diagonal
 * moved half a pixel down (0.35 px across itself). */
static void test_line_shift_is_aa(void **state)
{
    (void)state;
    unsigned char *diff = alloc_image(W, H);
    struct {
        const char *what;
        unsigned char *a, *b;
    } c[3] = {
        {"shallow line, 1 px right", shallow_line(0, 0, BLUE), shallow_line(0, 1, BLUE)},
        {"shallow line, 1 px left", shallow_line(0, 0, BLUE), shallow_line(0, -1, BLUE)},
        {"diagonal, 0.5 px down", line_image(W, H, 4.3, 1.0, 8, 56, BLUE),
         line_image(W, H, 4.8, 1.0, 8, 56, BLUE)},
    };
    for (int k = 0; k < 3; k++) {
        anet_compare_result on, off;
        compare_ok(c[k].a, c[k].b, W, H, 1, &on, diff);
        int red, yellow;
        count_marks(diff, W, H, &red, &yellow);
        compare_ok(c[k].a, c[k].b, W, H, 0, &off, NULL);
        print_message("%s: detect_aa 1: n_diff %ld, n_aa %ld; detect_aa 0: n_diff %ld\n", c[k].what,
                      on.n_diff, on.n_aa, off.n_diff);
        /* Differences allowed only in the image's first and last columns,
         * at most one: there the 3x3 window is clipped, and the one
         * white neighbour left may be the pixel the line moves onto, so
         * the white area shared by both images is out of sight. */
        int red_inside = 0;
        for (int y = 0; y < H; y++)
            for (int x = 1; x < W - 1; x++) {
                const unsigned char *d = pixel(diff, W, x, y);
                red_inside += d[0] == 255 && d[1] == 0 && d[2] == 0;
            }
        assert_int_equal(red_inside, 0);
        assert_true(on.n_diff <= 1);
        assert_true(on.n_aa >= W / 2);
        assert_int_equal(red, on.n_diff);
        assert_int_equal(yellow, on.n_aa);
        /* Detection only reclassifies: the same pixels are over the
         * threshold either way. */
        assert_int_equal(off.n_diff, on.n_diff + on.n_aa);
        assert_int_equal(off.n_aa, 0);
        free(c[k].a);
        free(c[k].b);
    }
    free(diff);
}

/* A line 2 px thick moved a whole pixel across itself: its solid core
 * moved, which pixelmatch's edge criterion alone would flag (its known
 * limit, mapbox/pixelmatch issue #74: rows of a horizontal line have only
 * 2 equal neighbours), but every pixel's colour is found within one pixel
 * in the other image both ways, so with detection on nothing is a
 * difference, and without it all of it is. Horizontal line, centre
 * y = 10.3: rows 9, 10, 11 covered 0.7, 1, 0.3; moved down one: rows 10,
 * 11, 12 covered 0.7, 1, 0.3: 4 pixels per column over the threshold. */
static void test_line_one_pixel_across_is_tolerated(void **state)
{
    (void)state;
    unsigned char *a = line_image(W, H, 10.3, 0.0, 0, W, BLUE);
    unsigned char *b = line_image(W, H, 11.3, 0.0, 0, W, BLUE);
    anet_compare_result on, off;
    compare_ok(a, b, W, H, 1, &on, NULL);
    compare_ok(a, b, W, H, 0, &off, NULL);
    print_message("horizontal line, 1 px across: detect_aa 1: n_diff %ld, n_aa %ld; "
                  "detect_aa 0: n_diff %ld\n",
                  on.n_diff, on.n_aa, off.n_diff);
    assert_int_equal(on.n_diff, 0);
    assert_int_equal(on.n_aa, 4 * W);
    assert_int_equal(off.n_diff, 4 * W);
    /* pixelmatch's rule keeps the two core rows (10 and 11) of every
     * column, the border columns too: row 10 is solid in a (no darker
     * neighbour) and in b its brightest neighbour, white row 9, is a
     * 0.7 pixel with only 2 equal neighbours in a; row 11 likewise. Rows
     * 9 and 12 are edge pixels next to white that both images share. */
    anet_compare_result pm;
    compare_pixelmatch(a, b, W, H, &pm, NULL);
    print_message("horizontal line, 1 px across, pixelmatch rule: n_diff %ld, n_aa %ld\n",
                  pm.n_diff, pm.n_aa);
    assert_int_equal(pm.n_diff, 2 * W);
    assert_int_equal(pm.n_aa, 2 * W);
    free(a);
    free(b);

    /* The diagonal moved one pixel down (0.71 px across) and one pixel
     * right (the same): forgiven with detection, flagged without. */
    const double shift[2][2] = {{5.3, 8}, {3.3, 9}}; /* y0, first column */
    for (int k = 0; k < 2; k++) {
        a = line_image(W, H, 4.3, 1.0, 8, 56, BLUE);
        b = line_image(W, H, shift[k][0], 1.0, (int)shift[k][1], 56 + (int)shift[k][1] - 8, BLUE);
        compare_ok(a, b, W, H, 1, &on, NULL);
        compare_ok(a, b, W, H, 0, &off, NULL);
        print_message("diagonal, 1 px %s: detect_aa 1: n_diff %ld, n_aa %ld; detect_aa 0: "
                      "n_diff %ld\n",
                      k == 0 ? "down" : "right", on.n_diff, on.n_aa, off.n_diff);
        assert_true(on.n_diff <= 2); /* the square ends, at most */
        assert_true(off.n_diff >= 48);
        assert_int_equal(off.n_diff, on.n_diff + on.n_aa);
        free(a);
        free(b);
    }
}

/* Test 4. Moved 3 and 5 pixels down (about 2.9 and 4.9 px across itself),
 * the line's solid core is somewhere new: at least one difference per
 * pixel of the line's length, with detection on. */
static void test_line_moved_is_diff(void **state)
{
    (void)state;
    long length = lround(ceil(W * sqrt(1.0 + SHALLOW_SLOPE * SHALLOW_SLOPE)));
    unsigned char *a = shallow_line(0, 0, BLUE);
    const int moves[2] = {3, 5};
    for (int k = 0; k < 2; k++) {
        unsigned char *b = shallow_line(moves[k], 0, BLUE);
        anet_compare_result r;
        compare_ok(a, b, W, H, 1, &r, NULL);
        print_message("shallow line, %d px down: n_diff %ld, n_aa %ld (line length %ld)\n",
                      moves[k], r.n_diff, r.n_aa, length);
        assert_true(r.n_diff >= length);
        free(b);
    }
    /* The diagonal moved 3 px right, too. */
    unsigned char *d0 = line_image(W, H, 4.3, 1.0, 8, 56, BLUE);
    unsigned char *d1 = line_image(W, H, 4.3 - 3, 1.0, 11, 59, BLUE);
    anet_compare_result r;
    compare_ok(d0, d1, W, H, 1, &r, NULL);
    long dlength = lround(ceil(48 * sqrt(2.0)));
    print_message("diagonal, 3 px right: n_diff %ld, n_aa %ld (line length %ld)\n", r.n_diff,
                  r.n_aa, dlength);
    assert_true(r.n_diff >= dlength);
    free(d0);
    free(d1);
    free(a);
}

/* Test 5. Same line, red instead of blue: of about the same brightness, so
 * the difference is in I and Q. The soft edges next to the shared white
 * background are AA; the solid core is the difference. */
static void test_line_recoloured_is_diff(void **state)
{
    (void)state;
    unsigned char *a = shallow_line(0, 0, BLUE), *b = shallow_line(0, 0, RED);
    anet_compare_result r;
    compare_ok(a, b, W, H, 1, &r, NULL);
    int solid = 0;
    for (size_t i = 0; i < (size_t)W * H; i++)
        solid += a[4 * i] == BLUE[0] && a[4 * i + 1] == BLUE[1] && a[4 * i + 2] == BLUE[2];
    print_message("shallow line, blue -> red: n_diff %ld, n_aa %ld (%d solid pixels)\n", r.n_diff,
                  r.n_aa, solid);
    assert_true(r.n_diff >= solid);
    free(a);
    free(b);
}

/* A hard line 1 px wide moved 1 px across itself (pixelmatch issue #74 in
 * its simplest form): rows 10 and 11 of every column differ. Neither is
 * an edge pixel by pixelmatch's test (the blue pixel has no darker
 * neighbour; the white one has 3 or more white neighbours), so
 * pixelmatch's rule counts 2 W; the displacement rule finds each colour
 * one row away in the other image and forgives them all. */
static void test_pixelmatch_hard_line_moved(void **state)
{
    (void)state;
    unsigned char *a = alloc_image(W, H), *b = alloc_image(W, H);
    fill(a, W, H, 255, 255, 255, 255);
    fill(b, W, H, 255, 255, 255, 255);
    for (int x = 0; x < W; x++) {
        memcpy(pixel(a, W, x, 10), BLUE, 3);
        memcpy(pixel(b, W, x, 11), BLUE, 3);
    }
    anet_compare_result pm, dflt;
    compare_pixelmatch(a, b, W, H, &pm, NULL);
    compare_ok(a, b, W, H, 1, &dflt, NULL);
    assert_int_equal(pm.n_diff, 2 * W);
    assert_int_equal(pm.n_aa, 0);
    assert_int_equal(dflt.n_diff, 0);
    assert_int_equal(dflt.n_aa, 2 * W);
    free(a);
    free(b);
}

/* Tied neighbours. In this 5 x 5 picture the centre M (grey) differs
 * between the images (a red in b, far from every colour near it, so the
 * displacement rule does not apply):
 *
 *     K K K W W        K dark grey 40, D black, W white
 *     K W D W W
 *     K K M W W        every other pixel the same in both images
 *     W W W W W
 *     W W W W W
 *
 * M's neighbours: none of its brightness, D the unique darkest, six
 * tied whites the brightest. D has no equal neighbour. The first white in
 * pixelmatch's scan order (column by column, top down) is (1, 1), walled
 * in by K and D: no white neighbour. So pixelmatch calls M no edge pixel
 * in either image and counts it; the anet rule tries every tied white,
 * finds (1, 3) with 5 white neighbours in both images, and calls it
 * anti-aliasing. */
static void test_pixelmatch_first_tie(void **state)
{
    (void)state;
    static const char *const rows[5] = {"KKKWW", "KWDWW", "KKMWW", "WWWWW", "WWWWW"};
    unsigned char a[5 * 5 * 4], b[5 * 5 * 4];
    for (int y = 0; y < 5; y++)
        for (int x = 0; x < 5; x++) {
            unsigned char *p = pixel(a, 5, x, y);
            int v = rows[y][x] == 'W' ? 255 : rows[y][x] == 'K' ? 40 : rows[y][x] == 'D' ? 0 : 128;
            p[0] = p[1] = p[2] = (unsigned char)v;
            p[3] = 255;
        }
    memcpy(b, a, sizeof a);
    const unsigned char m2[4] = {200, 60, 60, 255};
    memcpy(pixel(b, 5, 2, 2), m2, 4);
    anet_compare_result pm, dflt, off;
    compare_pixelmatch(a, b, 5, 5, &pm, NULL);
    compare_ok(a, b, 5, 5, 1, &dflt, NULL);
    compare_ok(a, b, 5, 5, 0, &off, NULL);
    assert_int_equal(off.n_diff, 1);
    assert_int_equal(pm.n_diff, 1);
    assert_int_equal(pm.n_aa, 0);
    assert_int_equal(dflt.n_diff, 0);
    assert_int_equal(dflt.n_aa, 1);
}

/* Semi-transparent pixels over pixelmatch 7's checkerboard. Its
 * published case: black at alpha 128 against opaque grey 127 is the same
 * over white (127.5) and differs over the dark pattern. And the pattern
 * itself: at byte offset k = 4 i each channel is 48 or 207 by the parity
 * of floor(k / c), c = 1, 1.618033988749895, 2.618033988749895: for
 * i = 0..3 green floor(0, 2.47, 4.94, 7.42) = 0, 2, 4, 7 and blue
 * floor(0, 1.53, 3.06, 4.58) = 0, 1, 3, 4, so the backgrounds are
 * (48,48,48), (48,48,207), (48,48,207), (48,207,48). A fully transparent
 * pixel against an opaque pixel of exactly that colour does not differ;
 * against white it does, and over white it is the other way round. */
static void test_checkerboard(void **state)
{
    (void)state;
    anet_compare_opts o = anet_compare_defaults();
    anet_compare_result r;
    const unsigned char half_black[4] = {0, 0, 0, 128}, grey[4] = {127, 127, 127, 255};
    for (int rule = 0; rule < 2; rule++) {
        o.rule = (anet_compare_rule)rule;
        o.blend = ANET_COMPARE_BLEND_WHITE;
        compare_with(half_black, grey, 1, 1, &o, &r, NULL);
        assert_int_equal(r.n_diff, 0);
        o.blend = ANET_COMPARE_BLEND_CHECKERBOARD;
        compare_with(half_black, grey, 1, 1, &o, &r, NULL);
        assert_int_equal(r.n_diff, 1);
    }
    const unsigned char pattern[4][3] = {{48, 48, 48}, {48, 48, 207}, {48, 48, 207}, {48, 207, 48}};
    unsigned char clear[16] = {0}, bg[16], white[16];
    memset(white, 255, sizeof white);
    for (int i = 0; i < 4; i++) {
        memcpy(bg + 4 * i, pattern[i], 3);
        bg[4 * i + 3] = 255;
    }
    o.rule = ANET_COMPARE_RULE_PIXELMATCH;
    o.detect_aa = 0;
    o.blend = ANET_COMPARE_BLEND_CHECKERBOARD;
    compare_with(clear, bg, 4, 1, &o, &r, NULL);
    assert_int_equal(r.n_diff, 0);
    compare_with(clear, white, 4, 1, &o, &r, NULL);
    assert_int_equal(r.n_diff, 4);
    o.blend = ANET_COMPARE_BLEND_WHITE;
    compare_with(clear, bg, 4, 1, &o, &r, NULL);
    assert_int_equal(r.n_diff, 4);
    compare_with(clear, white, 4, 1, &o, &r, NULL);
    assert_int_equal(r.n_diff, 0);
    /* The pattern runs on over rows by pixel index (i = 4 y + x in a 4 x 2
     * image): green floor(k / 1.618...) for i = 4..7 is 9, 12, 14, 17,
     * blue floor(k / 2.618...) 6, 7, 9, 10, so (48, 207, 48) is the
     * background at i = 3, 4 and 7 only: transparent pixels against it
     * everywhere differ at the other 5. */
    unsigned char clear2[8 * 4] = {0}, green2[8 * 4];
    for (int i = 0; i < 8; i++) {
        memcpy(green2 + 4 * i, pattern[3], 3);
        green2[4 * i + 3] = 255;
    }
    o.blend = ANET_COMPARE_BLEND_CHECKERBOARD;
    compare_with(clear2, green2, 4, 2, &o, &r, NULL);
    assert_int_equal(r.n_diff, 5);
}

/* The anet rule forgives everything pixelmatch's does and more: on random
 * pictures of few colours (many ties), with any threshold, every pixel it
 * counts pixelmatch counts too, and both see the same pixels over the
 * threshold. */
static void test_rules_nested(void **state)
{
    (void)state;
    static const unsigned char palette[4][3] = {
        {255, 255, 255}, {31, 89, 217}, {214, 39, 40}, {40, 40, 40}};
    const int w = 41, h = 29;
    unsigned char *a = alloc_image(w, h), *b = alloc_image(w, h);
    unsigned char *da = alloc_image(w, h), *dp = alloc_image(w, h);
    uint64_t s = 0x9e3779b97f4a7c15u;
    long total_anet = 0, total_pm = 0;
    for (int trial = 0; trial < 20; trial++) {
        for (int i = 0; i < w * h; i++) {
            s = s * 6364136223846793005u + 1442695040888963407u;
            int blob = (int)((s >> 33) % 4), change = (int)((s >> 40) % 100) < 25;
            const unsigned char *c = palette[i % 7 < 4 ? blob : (i / w) % 4];
            memcpy(a + 4 * i, c, 3);
            a[4 * i + 3] = 255;
            memcpy(b + 4 * i, change ? palette[(blob + 1) % 4] : c, 3);
            b[4 * i + 3] = 255;
        }
        anet_compare_opts o = anet_compare_defaults();
        o.threshold = trial % 2 ? 0.1 : 0.05;
        anet_compare_result ra, rp;
        compare_with(a, b, w, h, &o, &ra, da);
        o.rule = ANET_COMPARE_RULE_PIXELMATCH;
        compare_with(a, b, w, h, &o, &rp, dp);
        assert_int_equal(ra.n_diff + ra.n_aa, rp.n_diff + rp.n_aa);
        assert_true(ra.n_diff <= rp.n_diff);
        for (int i = 0; i < w * h; i++)
            if (da[4 * i] == 255 && da[4 * i + 1] == 0 && da[4 * i + 2] == 0)
                assert_true(dp[4 * i] == 255 && dp[4 * i + 1] == 0 && dp[4 * i + 2] == 0);
        total_anet += ra.n_diff;
        total_pm += rp.n_diff;
    }
    print_message("random few-colour pictures: anet rule %ld, pixelmatch rule %ld differing\n",
                  total_anet, total_pm);
    assert_true(total_anet < total_pm);
    free(a);
    free(b);
    free(da);
    free(dp);
}

/* Test 6. RMSE and PSNR from hand-worked values. */
static void test_rmse_psnr(void **state)
{
    (void)state;
    const int w = 10, h = 6;
    unsigned char *a = alloc_image(w, h), *b = alloc_image(w, h);
    anet_compare_result r;

    /* Every R, G, B byte 10 apart (alpha equal): rmse 10. */
    fill(a, w, h, 100, 150, 200, 255);
    fill(b, w, h, 110, 140, 210, 255);
    compare_ok(a, b, w, h, 0, &r, NULL);
    assert_close(r.rmse, 10.0, 1e-9);
    assert_close(r.psnr, 20.0 * log10(25.5), 1e-9);
    assert_int_equal(r.max_channel_diff, 10);

    /* Half the pixels 20 apart in each of R, G, B: mean square 400 / 2. */
    fill(b, w, h, 100, 150, 200, 255);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w / 2; x++) {
            unsigned char *p = pixel(b, w, x, y);
            p[0] = 120;
            p[1] = 130;
            p[2] = 220;
        }
    compare_ok(a, b, w, h, 0, &r, NULL);
    assert_close(r.rmse, sqrt(200.0), 1e-9);
    assert_close(r.psnr, 20.0 * log10(255.0 / sqrt(200.0)), 1e-9);
    assert_int_equal(r.max_channel_diff, 20);

    /* Alpha counts for the largest channel difference, not for the RMSE. */
    fill(b, w, h, 100, 150, 200, 250);
    compare_ok(a, b, w, h, 0, &r, NULL);
    assert_int_equal(r.max_channel_diff, 5);
    assert_true(r.rmse == 0.0);
    assert_true(isinf(r.psnr));
    free(a);
    free(b);
}

/* Test 7. Bad arguments: ANET_EINPUT, a message, and the result untouched. */
static void test_bad_arguments(void **state)
{
    (void)state;
    const int w = 4, h = 3;
    unsigned char *a = alloc_image(w, h);
    fill(a, w, h, 255, 255, 255, 255);
    anet_compare_opts ok = anet_compare_defaults();
    anet_compare_opts neg = {.threshold = -0.01, .detect_aa = 1};
    anet_compare_opts big = {.threshold = 1.5, .detect_aa = 1};
    anet_compare_opts nan_t = {.threshold = NAN, .detect_aa = 1};
    anet_compare_opts bad_rule = {.threshold = 0.1, .detect_aa = 1, .rule = (anet_compare_rule)2};
    anet_compare_opts bad_blend = {
        .threshold = 0.1, .detect_aa = 1, .blend = (anet_compare_blend)-1};
    anet_compare_result res;
    struct {
        const unsigned char *e, *b;
        int w, h;
        const anet_compare_opts *o;
        anet_compare_result *r;
        const char *want;
    } c[] = {
        {NULL, a, w, h, &ok, &res, "expected image is NULL"},
        {a, NULL, w, h, &ok, &res, "actual image is NULL"},
        {a, a, w, h, &ok, NULL, "result is NULL"},
        {a, a, 0, h, &ok, &res, "sides must be >= 1"},
        {a, a, w, -2, &ok, &res, "sides must be >= 1"},
        {a, a, w, h, &neg, &res, "outside [0, 1]"},
        {a, a, w, h, &big, &res, "outside [0, 1]"},
        {a, a, w, h, &nan_t, &res, "outside [0, 1]"},
        {a, a, w, h, &bad_rule, &res, "unknown rule 2"},
        {a, a, w, h, &bad_blend, &res, "unknown blend -1"},
    };
    for (size_t k = 0; k < sizeof c / sizeof c[0]; k++) {
        anet_error err;
        anet_error_reset(&err);
        memset(&res, 0x5a, sizeof res);
        anet_compare_result before = res;
        int rc = anet_compare_images(c[k].e, c[k].b, c[k].w, c[k].h, c[k].o, c[k].r, NULL, &err);
        assert_int_equal(rc, ANET_EINPUT);
        assert_int_equal(err.status, ANET_EINPUT);
        if (strstr(err.text, c[k].want) == NULL)
            fail_msg("case %zu: message \"%s\" lacks \"%s\"", k, err.text, c[k].want);
        assert_memory_equal(&res, &before, sizeof res);
    }
    /* err may be NULL */
    assert_int_equal(anet_compare_images(NULL, a, w, h, NULL, &res, NULL, NULL), ANET_EINPUT);
    free(a);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_defaults),
        cmocka_unit_test(test_identical),
        cmocka_unit_test(test_one_pixel),
        cmocka_unit_test(test_alpha_over_white),
        cmocka_unit_test(test_threshold_ends),
        cmocka_unit_test(test_default_threshold_boundary),
        cmocka_unit_test(test_line_shift_is_aa),
        cmocka_unit_test(test_line_one_pixel_across_is_tolerated),
        cmocka_unit_test(test_line_moved_is_diff),
        cmocka_unit_test(test_line_recoloured_is_diff),
        cmocka_unit_test(test_pixelmatch_hard_line_moved),
        cmocka_unit_test(test_pixelmatch_first_tie),
        cmocka_unit_test(test_checkerboard),
        cmocka_unit_test(test_rules_nested),
        cmocka_unit_test(test_rmse_psnr),
        cmocka_unit_test(test_bad_arguments),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
