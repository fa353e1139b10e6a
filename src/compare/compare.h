/* Perceptual comparison of two RGBA8 images, for snapshot tests against
 * golden images (rendered networks: thin anti-aliased coloured lines on
 * white).
 *
 * The per-pixel measure is pixelmatch's: both pixels are blended over white
 * by their alpha, converted to YIQ, and the weighted squared distance
 * 0.5053 dY^2 + 0.299 dI^2 + 0.1957 dQ^2 (at most 35215, red against
 * cyan) is compared with 35215 * threshold^2. A pixel over the threshold
 * is a difference, unless anti-aliasing detection is on and the pixel looks
 * like an anti-aliased edge pixel in either image or its colours are each
 * found within one pixel in the other image (compare.c describes the
 * criteria); those are counted apart, so a line whose soft edges moved, or
 * that moved by one pixel, does not fail a test while a line that moved by
 * 3 pixels or more, vanished or changed colour does.
 *
 * Independently of the threshold the result also carries plain byte
 * statistics (largest channel difference, RMSE and PSNR over R, G, B).
 */
#ifndef ANET_COMPARE_H
#define ANET_COMPARE_H

#include "core/error.h"

typedef struct {
    double threshold; /* perceptual colour distance threshold in [0, 1], as pixelmatch's
                         (0 = exact, 1 = anything goes); the library default is 0.1 */
    int detect_aa;    /* 1: pixels over the threshold that are anti-aliasing (edge) pixels
                         in either image are counted separately, not as differences */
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

/* Default options: threshold 0.1, detect_aa 1. */
anet_compare_opts anet_compare_defaults(void);

/* Compares two RGBA8 images of width x height (top row first, rows 4*width bytes apart).
   If diff is not NULL it receives a width x height RGBA8 diff image: pixels counted as
   differences pure red (255,0,0), anti-aliasing pixels yellow (255,255,0), every other
   pixel the expected image's luminance faded towards white (255 - 0.1*(255 - Y), Y of the
   pixel blended over white, rounded) so the picture stays recognisable; alpha 255. diff must
   not overlap either input. opts NULL means anet_compare_defaults(). ANET_OK, or ANET_EINPUT
   for bad arguments (NULL images or res, sizes < 1, threshold outside [0, 1] or NaN) with err
   set and res untouched. */
int anet_compare_images(const unsigned char *expected, const unsigned char *actual, int width,
                        int height, const anet_compare_opts *opts, anet_compare_result *res,
                        unsigned char *diff, anet_error *err);

#endif
