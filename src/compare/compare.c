/* Perceptual image comparison (compare.h), after pixelmatch's published
 * description: YIQ colour distance over white, and anti-aliasing detection
 * after V. Vysniauskas, "Anti-aliased Pixel and Intensity Slope Detector"
 * (2009), as pixelmatch adapts it.
 *
 * The anti-aliasing criterion implemented here, for a pixel P of image A
 * (the other image being B):
 *
 *   1. Look at P's neighbours in A (8, or fewer at the image border). Count
 *      those of exactly P's brightness (the Y of YIQ, after blending over
 *      white). A pixel on the image border starts the count at 1, as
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
 * Decision where the description is silent: when several neighbours share
 * the darkest (or brightest) brightness, pixelmatch keeps the first in its
 * scan order. Here every tied neighbour is tried, so the answer does not
 * depend on scan order (a picture and its mirror image give the same
 * counts; in trials with a line moved one pixel sideways, first in scan
 * order flagged 10 pixels for slope -0.37 where trying every tie flagged
 * 1). Against white backgrounds the brightest neighbours are usually
 * several tied white pixels, and any one of them being inside the white
 * area in both images is the evidence the test wants.
 *
 * A pixel over the threshold is AA when the criterion holds with A the
 * expected image or with A the actual one.
 *
 * What that criterion alone does not forgive (its known limit, pixelmatch
 * issue #74): on a thin line the pixels of the solid core have too few
 * equal neighbours to count as "many siblings", and a solid pixel has no
 * darker neighbour. So a line 2 px wide moved a whole pixel across itself
 * would keep about two differences per pixel of its length. Renderers
 * (another Mesa, another CPU's rounding) do move thin lines by a pixel, so
 * anti-aliasing detection here also forgives a displacement of at most one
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
    anet_compare_opts o = {.threshold = 0.1, .detect_aa = 1};
    return o;
}

/* The pixel at (x, y) of a width-wide RGBA8 image. */
static const unsigned char *pixel_at(const unsigned char *img, int width, int x, int y)
{
    return img + 4 * ((size_t)y * (size_t)width + (size_t)x);
}

/* One colour channel composited over white: alpha 0 is white, alpha 255
 * the channel itself. Comparing composited colours makes a transparent
 * pixel equal to a white one, which is what a viewer sees. */
static double over_white(unsigned char c, unsigned char a)
{
    return 255.0 + (c - 255.0) * (a / 255.0);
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

/* Brightness (Y) of a pixel composited over white. */
static double brightness(const unsigned char *p)
{
    return yiq_y(over_white(p[0], p[3]), over_white(p[1], p[3]), over_white(p[2], p[3]));
}

/* Weighted squared YIQ distance of two pixels, 0..35215. */
static double color_delta(const unsigned char *p1, const unsigned char *p2)
{
    double r1 = over_white(p1[0], p1[3]), g1 = over_white(p1[1], p1[3]);
    double b1 = over_white(p1[2], p1[3]);
    double r2 = over_white(p2[0], p2[3]), g2 = over_white(p2[1], p2[3]);
    double b2 = over_white(p2[2], p2[3]);
    double dy = yiq_y(r1, g1, b1) - yiq_y(r2, g2, b2);
    double di = yiq_i(r1, g1, b1) - yiq_i(r2, g2, b2);
    double dq = yiq_q(r1, g1, b1) - yiq_q(r2, g2, b2);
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

/* Whether (x, y) of img looks like an anti-aliased edge pixel, other being
 * the image it is compared with (the criterion at the top of the file). */
static int is_antialiased(const unsigned char *img, const unsigned char *other, int x, int y,
                          int width, int height)
{
    window w = window_around(x, y, width, height);
    double yc = brightness(pixel_at(img, width, x, y));
    int equal = w.on_border;
    double darkest = 0.0, brightest = 0.0; /* most negative / positive Y - yc */

    for (int ny = w.y0; ny <= w.y1; ny++)
        for (int nx = w.x0; nx <= w.x1; nx++) {
            if (nx == x && ny == y)
                continue;
            double d = brightness(pixel_at(img, width, nx, ny)) - yc;
            if (d == 0.0) {
                if (++equal > 2)
                    return 0;
            } else if (d < darkest) {
                darkest = d;
            } else if (d > brightest) {
                brightest = d;
            }
        }
    if (darkest == 0.0 || brightest == 0.0)
        return 0;

    /* Brightness is recomputed from the same bytes by the same code, so the
     * extremes compare equal exactly. */
    for (int ny = w.y0; ny <= w.y1; ny++)
        for (int nx = w.x0; nx <= w.x1; nx++) {
            if (nx == x && ny == y)
                continue;
            double d = brightness(pixel_at(img, width, nx, ny)) - yc;
            if ((d == darkest || d == brightest) && has_many_siblings(img, nx, ny, width, height) &&
                has_many_siblings(other, nx, ny, width, height))
                return 1;
        }
    return 0;
}

/* Whether the colour of (x, y) in a occurs, within max_delta, in the 3x3
 * window around (x, y) in b (criterion 4 at the top of the file). */
static int found_near(const unsigned char *a, const unsigned char *b, int x, int y, int width,
                      int height, double max_delta)
{
    window w = window_around(x, y, width, height);
    const unsigned char *p = pixel_at(a, width, x, y);
    for (int ny = w.y0; ny <= w.y1; ny++)
        for (int nx = w.x0; nx <= w.x1; nx++)
            if (color_delta(p, pixel_at(b, width, nx, ny)) <= max_delta)
                return 1;
    return 0;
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
            if (color_delta(pe, pa) > max_delta) {
                if (o.detect_aa &&
                    (is_antialiased(expected, actual, x, y, width, height) ||
                     is_antialiased(actual, expected, x, y, width, height) ||
                     (found_near(expected, actual, x, y, width, height, max_delta) &&
                      found_near(actual, expected, x, y, width, height, max_delta)))) {
                    n_aa++;
                    if (pd != NULL)
                        put_rgb(pd, 255, 255, 0);
                } else {
                    n_diff++;
                    if (pd != NULL)
                        put_rgb(pd, 255, 0, 0);
                }
            } else if (pd != NULL) {
                double v = 255.0 - DIFF_FADE * (255.0 - brightness(pe));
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
