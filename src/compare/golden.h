/* Golden-image checks: two PNG files compared under a tolerance (the
 * `anet compare` command and `anet run --compare-to`), golden copies made
 * with `--update-golden`, and the HTML report of a comparison
 * (docs/ci.md).
 *
 * A comparison passes when every tolerance holds: at most max_diff_pixels
 * differing pixels, at most max_diff_fraction of the pixels differing, and a
 * PSNR of at least min_psnr dB, with differences judged by the perceptual
 * metric of compare/compare.h (threshold, anti-aliasing detection).
 * Images of different sizes never pass.
 */
#ifndef ANET_GOLDEN_H
#define ANET_GOLDEN_H

#include <stddef.h>

#include "compare/compare.h"
#include "core/error.h"

typedef struct {
    anet_compare_opts cmp;    /* threshold (default 0.1), detect_aa (default 1), rule, blend */
    long max_diff_pixels;     /* default 8 */
    double max_diff_fraction; /* default 1e-4 */
    double min_psnr;          /* dB; default 30 */
} anet_tolerance;

/* The documented defaults (docs/ci.md, "Tolerances"). */
anet_tolerance anet_tolerance_defaults(void);

typedef enum {
    ANET_GOLDEN_SAME = 0,  /* within the tolerance */
    ANET_GOLDEN_DIFFERENT, /* outside it */
    ANET_GOLDEN_SIZE,      /* the sizes differ */
    ANET_GOLDEN_MISSING    /* no golden image (run --update-golden) */
} anet_golden_status;

/* One comparison. */
typedef struct {
    anet_golden_status status;
    int exp_w, exp_h, act_w, act_h; /* the two sizes */
    anet_compare_result res;        /* valid for SAME and DIFFERENT */
    char why[256];                  /* for DIFFERENT: the tolerances that failed */
} anet_golden_item;

/* Compares the PNG files expected and actual under tol. If diff_path is not
 * NULL and the sizes agree, writes the diff image there (atomically). A
 * missing expected file is ANET_GOLDEN_MISSING when missing_ok, else an
 * error. ANET_OK with *item filled, or the error (ANET_EIO: a file cannot
 * be read or written; ANET_EINPUT: not a PNG, truncated, bad tolerance)
 * naming the file. */
int anet_golden_compare_files(const char *expected, const char *actual, const anet_tolerance *tol,
                              const char *diff_path, int missing_ok, anet_golden_item *item,
                              anet_error *err);

/* Copies the file src to dst (directories created, written under a
 * temporary name and renamed). ANET_OK or ANET_EIO naming the file. */
int anet_golden_copy(const char *src, const char *dst, anet_error *err);

/* One row of a report: an image's name, its files and its comparison. */
typedef struct {
    const char *name;     /* as the scene names it ("final.png") */
    const char *expected; /* paths of the files; diff may be NULL (none made) */
    const char *actual;
    const char *diff;
    anet_golden_item item;
} anet_golden_row;

/* Writes the HTML report of n rows into the directory dir (created): an
 * index.html and, beside it, copies of every image it shows, so the folder
 * is self-contained; failing rows first, then the rest in the given order.
 * ANET_OK or ANET_EIO. */
int anet_golden_report(const char *dir, const char *title, const anet_golden_row *rows, int n,
                       const anet_tolerance *tol, anet_error *err);

/* A status word for tables: "ok", "DIFFERENT", "SIZE", "NO GOLDEN". */
const char *anet_golden_status_name(anet_golden_status s);

#endif
