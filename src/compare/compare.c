/* Perceptual image comparison (compare.h), after pixelmatch's published
 * description (versions 5 to 7): YIQ colour distance, and anti-aliasing
 * detection after V. Vysniauskas, "Anti-aliased Pixel and Intensity Slope
 * Detector" (2009), as pixelmatch adapts it.
 *
 * Colour distance. For two pixels p and q, each channel's difference is
 * taken after blending each pixel over a background colour bg by its
 * alpha: dC = (C_p a_p - C_q a_q - bg (a_p - a_q)) / 255, which is
 * C_p - C_q exactly when both are opaque. dR, dG, dB give dY, dI, dQ and
 * the distance 0.5053 dY^2 + 0.299 dI^2 + 0.1957 dQ^2. Computing the
 * difference first, in that order, is pixelmatch 7's arithmetic, so the
 * distance is the same double and a pixel lands on the same side of the
 * threshold as it does there. bg is white, or with
 * ANET_COMPARE_BLEND_CHECKERBOARD pixelmatch 7's pattern: for a pixel at
 * byte offset k = 4 i (i its index, row by row), each channel is 48 or
 * 207 by the parity of floor(k / c), c being 1 for red (k is even, so red
 * is always 48), the golden ratio 1.618033988749895 for green and its
 * square 2.618033988749895 for blue. The background is the first pixel's:
 * the pixel's own when the two images are compared at one place, the
 * centre's when a pixel is compared with its neighbours.
 *
 * The anti-aliasing (edge) criterion, for a pixel P of image A (the other
 * image being B):
 *
 *   1. Look at P's neighbours in A (8, or fewer at the image border). Count
 *      those of exactly P's brightness (dY = 0 as above, the background
 *      P's). A pixel on the image border starts the count at 1, as
 *      pixelmatch does: it has fewer neighbours, so fewer equal ones are
 *      needed to call it part of a flat area. More than 2 equal: P lies in
 *      a flat area or along a flat edge, not in an AA ramp; not AA.
 *   2. P needs at least one darker and at least one brighter neighbour:
 *      an AA pixel is an intermediate shade between two sides. If either
 *      is missing, not AA.
 *   3. Take the darkest and the brightest neighbours. If one of them has
 *      "many siblings" (3 or more of its own neighbours of exactly its
 *      RGBA bytes, border again counting as one) in A and also in B, P is
 *      AA: it sits next to a solid region that both images have, so P is
 *      the soft edge of a shape present in both, not a new feature.
 *
 * When several neighbours share the darkest (or brightest) brightness,
 * pixelmatch keeps the first in its scan order: column by column, each
 * column top to bottom. ANET_COMPARE_RULE_PIXELMATCH does the same. The
 * anet rule tries every tied neighbour instead, so its answer does not
 * depend on scan order (a picture and its mirror image give the same
 * counts; in trials with a line moved one pixel sideways, first in scan
 * order flagged 10 pixels for slope -0.37 where trying every tie flagged
 * 1). Against white backgrounds the brightest neighbours are usually
 * several tied white pixels, and any one of them being inside the white
 * area in both images is the evidence the test wants.
 *
 * A pixel over the threshold is AA when the criterion holds with A the
 * expected image or with A the actual one. With
 * ANET_COMPARE_RULE_PIXELMATCH that is all, and the differing pixels are
 * the ones pixelmatch counts.
 *
 * What that criterion alone does not forgive (its known limit, pixelmatch
 * issue #74): on a thin line the pixels of the solid core have too few
 * equal neighbours to count as "many siblings", and a solid pixel has no
 * darker neighbour. So a line 2 px wide moved a whole pixel across itself
 * would keep about two differences per pixel of its length. Renderers
 * (another Mesa, another CPU's rounding) do move thin lines by a pixel, so
 * the anet rule (the default) also forgives a displacement of at most one
 * pixel:
 *
 *   4. The pixel's colour in the expected image occurs, within the
 *      threshold, somewhere in the 3x3 window around it in the actual
 *      image, AND its colour in the actual image occurs within the window
 *      in the expected image.
 *
 * Both directions are needed: a link that vanished leaves white that the
 * expected window may hold, but the expected blue is nowhere near in the
 * actual image; a recoloured link's new colour is nowhere in the expected
 * window. A line moved 3 pixels or more has its core where the other image
 * has no such colour within one pixel, so it stays a difference.
 * tests/test_compare.c pins both: a 1-pixel shift of a 2-pixel line all
 * forgiven, 3 and 5 pixels caught.
 */
#include "compare/compare.h"

#include <limits.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>

#include "core/status.h"

/* pixelmatch's bound on the weighted YIQ distance: the largest is red
 * against cyan (35214.7); black against white is only 32857. */
#define MAX_YIQ_DELTA 35215.0

/* How much of the expected image's darkness shows through in the diff
 * image's unchanged pixels. */
#define DIFF_FADE 0.1

anet_compare_opts anet_compare_defaults(void)
{
    anet_compare_opts o = {.threshold = 0.1,
                           .detect_aa = 1,
                           .rule = ANET_COMPARE_RULE_ANET,
                           .blend = ANET_COMPARE_BLEND_WHITE};
    return o;
}

static const char *const RULE_NAMES[] = {"anet", "pixelmatch"};
static const char *const BLEND_NAMES[] = {"white", "checkerboard"};

const char *anet_compare_rule_name(anet_compare_rule rule)
{
    return (unsigned)rule < 2 ? RULE_NAMES[rule] : NULL;
}

const char *anet_compare_blend_name(anet_compare_blend blend)
{
    return (unsigned)blend < 2 ? BLEND_NAMES[blend] : NULL;
}

void anet_compare_describe(const anet_compare_opts *o, char *buf, size_t n)
{
    snprintf(buf, n, "threshold %g, anti-aliasing %s%s", o->threshold,
             !o->detect_aa                             ? "counted"
             : o->rule == ANET_COMPARE_RULE_PIXELMATCH ? "detected by pixelmatch's rule"
                                                       : "detected",
             o->blend == ANET_COMPARE_BLEND_CHECKERBOARD
                 ? ", semi-transparent pixels over a checkerboard"
                 : "");
}

/* The pixel at (x, y) of a width-wide RGBA8 image. */
static const unsigned char *pixel_at(const unsigned char *img, int width, int x, int y)
{
    return img + 4 * ((size_t)y * (size_t)width + (size_t)x);
}

/* NTSC YIQ coefficients as pixelmatch uses them. */
static double yiq_y(double r, double g, double b)
{
    return r * 0.29889531 + g * 0.58662247 + b * 0.11448223;
}

static double yiq_i(double r, double g, double b)
{
    return r * 0.59597799 - g * 0.27417610 - b * 0.32180189;
}

static double yiq_q(double r, double g, double b)
{
    return r * 0.21147017 - g * 0.52261711 + b * 0.31114694;
}

/* Brightness (Y) of a pixel composited over white, for the diff image. */
static double brightness_over_white(const unsigned char *p)
{
    double a = p[3] / 255.0;
    return yiq_y(255.0 + (p[0] - 255.0) * a, 255.0 + (p[1] - 255.0) * a,
                 255.0 + (p[2] - 255.0) * a);
}

/* What semi-transparent pixels are blended over, for comparisons whose
 * first pixel is at (x, y): white, or the checkerboard (top of the
 * file). */
typedef struct {
    int rgb[3];
} background;

static background background_at(anet_compare_blend blend, int width, int x, int y)
{
    background bg = {{255, 255, 255}};
    if (blend == ANET_COMPARE_BLEND_CHECKERBOARD) {
        size_t k = 4 * ((size_t)y * (size_t)width + (size_t)x);
        bg.rgb[0] = 48 + 159 * (int)(k % 2);
        bg.rgb[1] = 48 + 159 * (int)((size_t)((double)k / 1.618033988749895) % 2);
        bg.rgb[2] = 48 + 159 * (int)((size_t)((double)k / 2.618033988749895) % 2);
    }
    return bg;
}

/* dR, dG, dB of p against q, each blended over bg by its alpha (top of
 * the file); exact integers when both are opaque. */
static void rgb_delta(const unsigned char *p, const unsigned char *q, const background *bg,
                      double d[3])
{
    int da = p[3] - q[3];
    for (int c = 0; c < 3; c++)
        d[c] = p[3] == 255 && q[3] == 255
                   ? (double)(p[c] - q[c])
                   : (double)(p[c] * p[3] - q[c] * q[3] - bg->rgb[c] * da) / 255.0;
}

/* Y of p less Y of q, both blended over bg: 0 when they are equal. */
static double brightness_delta(const unsigned char *p, const unsigned char *q, const background *bg)
{
    double d[3];
    rgb_delta(p, q, bg, d);
    return yiq_y(d[0], d[1], d[2]);
}

/* Weighted squared YIQ distance of two pixels blended over bg, 0..35215. */
static double color_delta(const unsigned char *p, const unsigned char *q, const background *bg)
{
    double d[3];
    rgb_delta(p, q, bg, d);
    double dy = yiq_y(d[0], d[1], d[2]), di = yiq_i(d[0], d[1], d[2]);
    double dq = yiq_q(d[0], d[1], d[2]);
    return 0.5053 * dy * dy + 0.299 * di * di + 0.1957 * dq * dq;
}

/* The 3x3 window around (x, y) clipped to the image. */
typedef struct {
    int x0, y0, x1, y1;
    int on_border; /* the window was clipped: (x, y) is on the image border */
} window;

static window window_around(int x, int y, int width, int height)
{
    window w;
    w.x0 = x > 0 ? x - 1 : x;
    w.y0 = y > 0 ? y - 1 : y;
    w.x1 = x < width - 1 ? x + 1 : x;
    w.y1 = y < height - 1 ? y + 1 : y;
    w.on_border = w.x0 == x || w.x1 == x || w.y0 == y || w.y1 == y;
    return w;
}

/* Whether (x, y) has 3 or more neighbours of exactly its RGBA bytes (the
 * border counting as one, see the top of the file): it is inside a solid
 * region rather than on a ramp. */
static int has_many_siblings(const unsigned char *img, int x, int y, int width, int height)
{
    window w = window_around(x, y, width, height);
    const unsigned char *p = pixel_at(img, width, x, y);
    int equal = w.on_border;
    for (int ny = w.y0; ny <= w.y1; ny++)
        for (int nx = w.x0; nx <= w.x1; nx++) {
            if (nx == x && ny == y)
                continue;
            const unsigned char *n = pixel_at(img, width, nx, ny);
            if (n[0] == p[0] && n[1] == p[1] && n[2] == p[2] && n[3] == p[3] && ++equal > 2)
                return 1;
        }
    return 0;
}

/* Whether (x, y) has many siblings in both images (criterion 3). */
static int solid_in_both(const unsigned char *img, const unsigned char *other, int x, int y,
                         int width, int height)
{
    return has_many_siblings(img, x, y, width, height) &&
           has_many_siblings(other, x, y, width, height);
}

/* Whether (x, y) of img looks like an anti-aliased edge pixel, other being
 * the image it is compared with (the criterion at the top of the file;
 * tied extremes as the rule says). */
static int is_antialiased(const unsigned char *img, const unsigned char *other, int x, int y,
                          int width, int height, const anet_compare_opts *o)
{
    window w = window_around(x, y, width, height);
    const unsigned char *p = pixel_at(img, width, x, y);
    background bg = background_at(o->blend, width, x, y);
    int equal = w.on_border;
    double darkest = 0.0, brightest = 0.0;                  /* most negative / positive Y - Y(p) */
    int dark_x = x, dark_y = y, bright_x = x, bright_y = y; /* first of each in scan order */

    /* pixelmatch's scan order: column by column */
    for (int nx = w.x0; nx <= w.x1; nx++)
        for (int ny = w.y0; ny <= w.y1; ny++) {
            if (nx == x && ny == y)
                continue;
            double d = brightness_delta(pixel_at(img, width, nx, ny), p, &bg);
            if (d == 0.0) {
                if (++equal > 2)
                    return 0;
            } else if (d < darkest) {
                darkest = d;
                dark_x = nx;
                dark_y = ny;
            } else if (d > brightest) {
                brightest = d;
                bright_x = nx;
                bright_y = ny;
            }
        }
    if (darkest == 0.0 || brightest == 0.0)
        return 0;
    if (o->rule == ANET_COMPARE_RULE_PIXELMATCH)
        return solid_in_both(img, other, dark_x, dark_y, width, height) ||
               solid_in_both(img, other, bright_x, bright_y, width, height);

    /* Every tied extreme. The deltas are recomputed from the same bytes by
     * the same code, so they compare equal exactly. */
    for (int nx = w.x0; nx <= w.x1; nx++)
        for (int ny = w.y0; ny <= w.y1; ny++) {
            if (nx == x && ny == y)
                continue;
            double d = brightness_delta(pixel_at(img, width, nx, ny), p, &bg);
            if ((d == darkest || d == brightest) &&
                solid_in_both(img, other, nx, ny, width, height))
                return 1;
        }
    return 0;
}

/* Whether the colour of (x, y) in a occurs, within max_delta, in the 3x3
 * window around (x, y) in b (criterion 4 at the top of the file). */
static int found_near(const unsigned char *a, const unsigned char *b, int x, int y, int width,
                      int height, const background *bg, double max_delta)
{
    window w = window_around(x, y, width, height);
    const unsigned char *p = pixel_at(a, width, x, y);
    for (int ny = w.y0; ny <= w.y1; ny++)
        for (int nx = w.x0; nx <= w.x1; nx++)
            if (color_delta(p, pixel_at(b, width, nx, ny), bg) <= max_delta)
                return 1;
    return 0;
}

/* Whether the pixel (x, y), over the threshold, is classed as
 * anti-aliasing under o. */
static int classed_aa(const unsigned char *expected, const unsigned char *actual, int x, int y,
                      int width, int height, const anet_compare_opts *o, const background *bg,
                      double max_delta)
{
    if (!o->detect_aa)
        return 0;
    if (is_antialiased(expected, actual, x, y, width, height, o) ||
        is_antialiased(actual, expected, x, y, width, height, o))
        return 1;
    return o->rule == ANET_COMPARE_RULE_ANET &&
           found_near(expected, actual, x, y, width, height, bg, max_delta) &&
           found_near(actual, expected, x, y, width, height, bg, max_delta);
}

static void put_rgb(unsigned char *p, unsigned char r, unsigned char g, unsigned char b)
{
    p[0] = r;
    p[1] = g;
    p[2] = b;
    p[3] = 255;
}

int anet_compare_images(const unsigned char *expected, const unsigned char *actual, int width,
                        int height, const anet_compare_opts *opts, anet_compare_result *res,
                        unsigned char *diff, anet_error *err)
{
    if (expected == NULL || actual == NULL)
        return anet_error_set(err, ANET_EINPUT, "compare: %s image is NULL",
                              expected == NULL ? "expected" : "actual");
    if (res == NULL)
        return anet_error_set(err, ANET_EINPUT, "compare: result is NULL");
    if (width < 1 || height < 1)
        return anet_error_set(err, ANET_EINPUT, "compare: image size %d x %d: sides must be >= 1",
                              width, height);
    /* The byte count must fit a size_t and the pixel count a long. */
    if ((size_t)width > SIZE_MAX / 4 / (size_t)height ||
        (unsigned long)width > (unsigned long)LONG_MAX / (unsigned long)height)
        return anet_error_set(err, ANET_EINPUT, "compare: image size %d x %d is too large", width,
                              height);
    anet_compare_opts o = opts != NULL ? *opts : anet_compare_defaults();
    if (!(o.threshold >= 0.0 && o.threshold <= 1.0))
        return anet_error_set(err, ANET_EINPUT, "compare: threshold %g is outside [0, 1]",
                              o.threshold);
    if (anet_compare_rule_name(o.rule) == NULL)
        return anet_error_set(err, ANET_EINPUT, "compare: unknown rule %d", (int)o.rule);
    if (anet_compare_blend_name(o.blend) == NULL)
        return anet_error_set(err, ANET_EINPUT, "compare: unknown blend %d", (int)o.blend);

    double max_delta = MAX_YIQ_DELTA * o.threshold * o.threshold;
    long n_diff = 0, n_aa = 0;
    int max_channel = 0;
    /* Exact integer sum of squared byte differences: at most 3 * 255^2 per
     * pixel, so 64 bits hold any image whose byte count fits a size_t. */
    uint64_t sum_sq = 0;

    for (int y = 0; y < height; y++)
        for (int x = 0; x < width; x++) {
            const unsigned char *pe = pixel_at(expected, width, x, y);
            const unsigned char *pa = pixel_at(actual, width, x, y);
            for (int c = 0; c < 4; c++) {
                int d = abs(pe[c] - pa[c]);
                if (d > max_channel)
                    max_channel = d;
                if (c < 3)
                    sum_sq += (uint64_t)(d * d);
            }

            unsigned char *pd = diff != NULL ? diff + (pe - expected) : NULL;
            background bg = background_at(o.blend, width, x, y);
            if (color_delta(pe, pa, &bg) > max_delta) {
                if (classed_aa(expected, actual, x, y, width, height, &o, &bg, max_delta)) {
                    n_aa++;
                    if (pd != NULL)
                        put_rgb(pd, 255, 255, 0);
                } else {
                    n_diff++;
                    if (pd != NULL)
                        put_rgb(pd, 255, 0, 0);
                }
            } else if (pd != NULL) {
                double v = 255.0 - DIFF_FADE * (255.0 - brightness_over_white(pe));
                /* The Y coefficients sum to a hair over 1, so white may
                 * come out a hair over 255. */
                long g = lround(v);
                unsigned char gray = (unsigned char)(g > 255 ? 255 : g < 0 ? 0 : g);
                put_rgb(pd, gray, gray, gray);
            }
        }

    long n = (long)width * (long)height;
    res->width = width;
    res->height = height;
    res->n_pixels = n;
    res->n_diff = n_diff;
    res->n_aa = n_aa;
    res->diff_fraction = (double)n_diff / (double)n;
    res->max_channel_diff = max_channel;
    res->rmse = sqrt((double)sum_sq / (3.0 * (double)n));
    res->psnr = res->rmse == 0.0 ? INFINITY : 20.0 * log10(255.0 / res->rmse);
    return ANET_OK;
}

int anet_compare_blocks(const unsigned char *a, const unsigned char *b, int width, int height,
                        int nx, int ny, anet_compare_blocks_result *res, anet_error *err)
{
    if (a == NULL || b == NULL || res == NULL)
        return anet_error_set(err, ANET_EINPUT, "compare: blocks of a NULL image or result");
    if (width < 1 || height < 1 || nx < 1 || ny < 1 || nx > width || ny > height)
        return anet_error_set(err, ANET_EINPUT,
                              "compare: %d x %d blocks of a %d x %d image: need 1 .. width by "
                              "1 .. height",
                              nx, ny, width, height);
    *res = (anet_compare_blocks_result){0.0, 0.0, 0, 0};
    for (int j = 0; j < ny; j++)
        for (int i = 0; i < nx; i++) {
            int x0 = (int)((long)i * width / nx), x1 = (int)((long)(i + 1) * width / nx);
            int y0 = (int)((long)j * height / ny), y1 = (int)((long)(j + 1) * height / ny);
            double sa[3] = {0.0, 0.0, 0.0}, sb[3] = {0.0, 0.0, 0.0};
            for (int y = y0; y < y1; y++)
                for (int x = x0; x < x1; x++) {
                    size_t k = 4 * ((size_t)y * (size_t)width + (size_t)x);
                    for (int c = 0; c < 3; c++) {
                        sa[c] += a[k + c];
                        sb[c] += b[k + c];
                    }
                }
            double n = (double)(x1 - x0) * (y1 - y0), d = 0.0;
            for (int c = 0; c < 3; c++)
                d = fmax(d, fabs(sa[c] - sb[c]) / n);
            res->mean += d / ((double)nx * ny);
            if (d > res->max) {
                res->max = d;
                res->worst_i = i;
                res->worst_j = j;
            }
        }
    return ANET_OK;
}
