/* Perceptual comparison of two RGBA8 images, for snapshot tests against
 * golden images (rendered networks: thin anti-aliased coloured lines on
 * white).
 *
 * The per-pixel measure is pixelmatch's (versions 5 to 7, YIQ): the two
 * pixels' colours, each blended by its alpha over a background (white, or
 * pixelmatch 7's checkerboard), differ by dR, dG, dB; their YIQ
 * differences give the weighted squared distance
 * 0.5053 dY^2 + 0.299 dI^2 + 0.1957 dQ^2 (at most 35215, red against cyan),
 * compared with 35215 * threshold^2. A pixel over the threshold is a
 * difference unless anti-aliasing detection is on and it is classed as
 * anti-aliasing; those are counted apart. Two rules class it
 * (compare.c describes both):
 *
 *   - ANET_COMPARE_RULE_ANET (the default): pixelmatch's edge test in
 *     either image (every tied neighbour tried), or a displacement of at
 *     most one pixel: the pixel's colours are each found within one pixel
 *     in the other image. A line whose soft edges moved, or that moved by
 *     one pixel, does not fail a test, while a line that moved by 3 pixels
 *     or more, vanished or changed colour does.
 *   - ANET_COMPARE_RULE_PIXELMATCH: pixelmatch's edge test alone, with its
 *     choice among tied neighbours: n_diff is then the count pixelmatch 7
 *     returns for the same threshold (detect_aa 0 being its includeAA:
 *     true, blend its checkerboard option).
 *
 * Independently of the threshold the result also carries plain byte
 * statistics (largest channel difference, RMSE and PSNR over R, G, B).
 */
#ifndef ANET_COMPARE_H
#define ANET_COMPARE_H

#include <stddef.h>

#include "core/error.h"

/* Which pixels over the threshold detection classes as anti-aliasing. */
typedef enum {
    ANET_COMPARE_RULE_ANET = 0,  /* edge pixels, and colours displaced by at most one pixel */
    ANET_COMPARE_RULE_PIXELMATCH /* pixelmatch's edge test alone: pixelmatch's count */
} anet_compare_rule;

/* What a pixel with alpha < 255 is blended over before colours are compared. */
typedef enum {
    ANET_COMPARE_BLEND_WHITE = 0,   /* white: what a viewer sees on a page; pixelmatch 5 and 6,
                                       and 7 with checkerboard: false */
    ANET_COMPARE_BLEND_CHECKERBOARD /* pixelmatch 7's default: a fixed pattern of dark and light
                                       channels, so that two colours alike over white but not
                                       over black still differ */
} anet_compare_blend;

typedef struct {
    double threshold;         /* perceptual colour distance threshold in [0, 1], as pixelmatch's
                                 (0 = exact, 1 = anything goes); the library default is 0.1 */
    int detect_aa;            /* 1: pixels over the threshold that the rule classes as anti-aliasing
                                 are counted separately, not as differences */
    anet_compare_rule rule;   /* default ANET_COMPARE_RULE_ANET */
    anet_compare_blend blend; /* default ANET_COMPARE_BLEND_WHITE */
} anet_compare_opts;

typedef struct {
    int width, height;
    long n_pixels;
    long n_diff;          /* pixels over the threshold not classed as anti-aliasing */
    long n_aa;            /* pixels over the threshold classed as anti-aliasing */
    double diff_fraction; /* n_diff / n_pixels */
    int max_channel_diff; /* largest |difference| of any R, G, B or A byte, 0..255 */
    double rmse;          /* root mean square difference over the R, G, B bytes, 0..255 scale */
    double psnr;          /* 20 log10(255 / rmse) dB; INFINITY when rmse == 0 */
} anet_compare_result;

/* Default options: threshold 0.1, detect_aa 1, the anet rule, blending over white. */
anet_compare_opts anet_compare_defaults(void);

/* "anet", "pixelmatch"; "white", "checkerboard" (NULL for a value outside the enum). */
const char *anet_compare_rule_name(anet_compare_rule rule);
const char *anet_compare_blend_name(anet_compare_blend blend);

/* o in words for tables and reports, into buf (n bytes, truncated to fit):
   "threshold 0.1, anti-aliasing detected", then "by pixelmatch's rule" when
   it is that rule, "counted" without detection, and ", semi-transparent
   pixels over a checkerboard" when they are. */
void anet_compare_describe(const anet_compare_opts *o, char *buf, size_t n);

/* Compares two RGBA8 images of width x height (top row first, rows 4*width bytes apart).
   If diff is not NULL it receives a width x height RGBA8 diff image: pixels counted as
   differences pure red (255,0,0), anti-aliasing pixels yellow (255,255,0), every other
   pixel the expected image's luminance faded towards white (255 - 0.1*(255 - Y), Y of the
   pixel blended over white whatever opts->blend, rounded) so the picture stays recognisable;
   alpha 255. diff must not overlap either input. opts NULL means anet_compare_defaults().
   ANET_OK, or ANET_EINPUT for bad arguments (NULL images or res, sizes < 1, threshold outside
   [0, 1] or NaN, a rule or blend outside its enum) with err set and res untouched. */
int anet_compare_images(const unsigned char *expected, const unsigned char *actual, int width,
                        int height, const anet_compare_opts *opts, anet_compare_result *res,
                        unsigned char *diff, anet_error *err);

/* The two images' mean colours over a grid of nx x ny blocks (block (i, j)
   the pixels [i W / nx, (i + 1) W / nx) x [j H / ny, (j + 1) H / ny)),
   compared: per block the largest |difference| of the R, G or B mean (0..255
   scale), its largest and its mean over the blocks, and where the largest
   is: a downsampled comparison, for drawings meant to look alike from a
   distance though not pixel by pixel (the links' level of detail,
   docs/rendering.md). */
typedef struct {
    double max, mean; /* of the blocks' largest channel difference of means */
    int worst_i, worst_j;
} anet_compare_blocks_result;

/* ANET_OK, or ANET_EINPUT for NULL images or result, sizes < 1, or a grid
   not within 1 .. width by 1 .. height, with err set. */
int anet_compare_blocks(const unsigned char *a, const unsigned char *b, int width, int height,
                        int nx, int ny, anet_compare_blocks_result *res, anet_error *err);

#endif
