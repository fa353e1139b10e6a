#include "compare/golden.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "io/csv.h"
#include "io/png.h"

anet_tolerance anet_tolerance_defaults(void)
{
    anet_tolerance t;
    t.cmp = anet_compare_defaults();
    t.max_diff_pixels = 8;
    t.max_diff_fraction = 1e-4;
    t.min_psnr = 30.0;
    return t;
}

const char *anet_golden_status_name(anet_golden_status s)
{
    switch (s) {
    case ANET_GOLDEN_SAME:
        return "ok";
    case ANET_GOLDEN_DIFFERENT:
        return "DIFFERENT";
    case ANET_GOLDEN_SIZE:
        return "SIZE";
    default:
        return "NO GOLDEN";
    }
}

static int file_exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* The tolerances that fail for r, as one line into why; 0 if none. */
static int failures(const anet_tolerance *t, const anet_compare_result *r, char *why, size_t n)
{
    size_t k = 0;
    why[0] = '\0';
    int failed = 0;
    if (r->n_diff > t->max_diff_pixels) {
        k += (size_t)snprintf(why + k, n - k, "%ld differing pixels > %ld", r->n_diff,
                              t->max_diff_pixels);
        failed = 1;
    }
    if (k < n && r->diff_fraction > t->max_diff_fraction) {
        k += (size_t)snprintf(why + k, n - k, "%sdiffering fraction %.3g > %.3g",
                              failed ? "; " : "", r->diff_fraction, t->max_diff_fraction);
        failed = 1;
    }
    if (k < n && r->psnr < t->min_psnr) {
        snprintf(why + k, n - k, "%sPSNR %.2f dB < %.2f dB", failed ? "; " : "", r->psnr,
                 t->min_psnr);
        failed = 1;
    }
    return failed;
}

static int check_tolerance(const anet_tolerance *t, anet_error *err)
{
    if (!(t->cmp.threshold >= 0.0 && t->cmp.threshold <= 1.0))
        return anet_error_set(err, ANET_EINPUT, "threshold %g: must be in [0, 1]",
                              t->cmp.threshold);
    if (t->max_diff_pixels < 0)
        return anet_error_set(err, ANET_EINPUT, "max-diff-pixels %ld: must be >= 0",
                              t->max_diff_pixels);
    if (!(t->max_diff_fraction >= 0.0 && t->max_diff_fraction <= 1.0))
        return anet_error_set(err, ANET_EINPUT, "max-diff-fraction %g: must be in [0, 1]",
                              t->max_diff_fraction);
    if (isnan(t->min_psnr))
        return anet_error_set(err, ANET_EINPUT, "min-psnr is not a number");
    return ANET_OK;
}

int anet_golden_compare_files(const char *expected, const char *actual, const anet_tolerance *tol,
                              const char *diff_path, int missing_ok, anet_golden_item *item,
                              anet_error *err)
{
    memset(item, 0, sizeof *item);
    int rc = check_tolerance(tol, err);
    if (rc != ANET_OK)
        return rc;
    if (missing_ok && !file_exists(expected)) {
        item->status = ANET_GOLDEN_MISSING;
        snprintf(item->why, sizeof item->why, "no golden image %s (run with --update-golden)",
                 expected);
        return ANET_OK;
    }
    anet_png_image e = {0}, a = {0};
    if ((rc = anet_png_read(expected, &e, err)) != ANET_OK)
        return rc;
    if ((rc = anet_png_read(actual, &a, err)) != ANET_OK) {
        anet_png_image_free(&e);
        return rc;
    }
    item->exp_w = e.width;
    item->exp_h = e.height;
    item->act_w = a.width;
    item->act_h = a.height;
    if (e.width != a.width || e.height != a.height) {
        item->status = ANET_GOLDEN_SIZE;
        snprintf(item->why, sizeof item->why, "sizes differ: expected %d x %d, actual %d x %d",
                 e.width, e.height, a.width, a.height);
        anet_png_image_free(&e);
        anet_png_image_free(&a);
        return ANET_OK;
    }
    unsigned char *diff = NULL;
    if (diff_path != NULL && (diff = malloc((size_t)e.width * e.height * 4)) == NULL) {
        anet_png_image_free(&e);
        anet_png_image_free(&a);
        return anet_error_set(err, ANET_ENOMEM, "no memory for a %d x %d diff image", e.width,
                              e.height);
    }
    rc = anet_compare_images(e.rgba, a.rgba, e.width, e.height, &tol->cmp, &item->res, diff, err);
    if (rc == ANET_OK) {
        item->status = failures(tol, &item->res, item->why, sizeof item->why)
                           ? ANET_GOLDEN_DIFFERENT
                           : ANET_GOLDEN_SAME;
        if (diff != NULL)
            rc = anet_png_write(diff_path, diff, e.width, e.height, 4 * e.width, 4, NULL, 0, err);
    }
    free(diff);
    anet_png_image_free(&e);
    anet_png_image_free(&a);
    return rc;
}

/* Creates the directories leading to the file path. */
static int parent_dirs(const char *path, anet_error *err)
{
    char dir[2048];
    snprintf(dir, sizeof dir, "%s", path);
    char *slash = strrchr(dir, '/');
    if (slash == NULL || slash == dir)
        return ANET_OK;
    *slash = '\0';
    return anet_mkdirs(dir, err);
}

int anet_golden_copy(const char *src, const char *dst, anet_error *err)
{
    FILE *in = fopen(src, "rb");
    if (in == NULL)
        return anet_error_set(err, ANET_EIO, "%s: cannot read: %s", src, strerror(errno));
    int rc = parent_dirs(dst, err);
    anet_atomic a;
    if (rc == ANET_OK)
        rc = anet_atomic_open(&a, dst, err);
    if (rc != ANET_OK) {
        fclose(in);
        return rc;
    }
    char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, in)) > 0)
        if (fwrite(buf, 1, n, a.f) != n)
            break;
    int bad = ferror(in) || ferror(a.f);
    fclose(in);
    if (bad) {
        anet_atomic_abort(&a);
        return anet_error_set(err, ANET_EIO, "copying %s to %s failed", src, dst);
    }
    return anet_atomic_commit(&a, err);
}

/* ---- the HTML report --------------------------------------------------- */

static void html_text(FILE *f, const char *s)
{
    for (; *s != '\0'; s++)
        switch (*s) {
        case '<':
            fputs("&lt;", f);
            break;
        case '>':
            fputs("&gt;", f);
            break;
        case '&':
            fputs("&amp;", f);
            break;
        case '"':
            fputs("&quot;", f);
            break;
        default:
            fputc(*s, f);
        }
}

/* Copies an image into the report as "<index>-<role>.png"; its name into
 * name (size n). A missing source (no golden) gives "" and no error. */
static int report_image(const char *dir, int index, const char *role, const char *src, char *name,
                        size_t n, anet_error *err)
{
    name[0] = '\0';
    if (src == NULL || !file_exists(src))
        return ANET_OK;
    char dst[2048];
    snprintf(name, n, "%d-%s.png", index, role);
    snprintf(dst, sizeof dst, "%s/%s", dir, name);
    return anet_golden_copy(src, dst, err);
}

static void figure(FILE *f, const char *caption, const char *file)
{
    fputs("<figure>", f);
    if (file[0] != '\0') {
        fputs("<img src=\"", f);
        html_text(f, file);
        fputs("\" alt=\"", f);
        html_text(f, caption);
        fputs("\">", f);
    } else
        fputs("<div class=\"none\">none</div>", f);
    fprintf(f, "<figcaption>%s</figcaption></figure>\n", caption);
}

static int failing(const anet_golden_row *r)
{
    return r->item.status != ANET_GOLDEN_SAME;
}

int anet_golden_report(const char *dir, const char *title, const anet_golden_row *rows, int n,
                       const anet_tolerance *tol, anet_error *err)
{
    int rc = anet_mkdirs(dir, err);
    if (rc != ANET_OK)
        return rc;
    char path[2048];
    snprintf(path, sizeof path, "%s/index.html", dir);
    anet_atomic a;
    if ((rc = anet_atomic_open(&a, path, err)) != ANET_OK)
        return rc;
    FILE *f = a.f;
    int n_fail = 0;
    for (int i = 0; i < n; i++)
        n_fail += failing(&rows[i]);
    fputs("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>", f);
    html_text(f, title);
    fputs("</title>\n<style>\n"
          "body{font-family:sans-serif;margin:1.5em;color:#222}\n"
          "section{border:1px solid #ccc;border-radius:6px;padding:.6em 1em;margin:1em 0}\n"
          "section.fail{border-color:#c00;background:#fff5f5}\n"
          "h2{font-size:1.1em;margin:.2em 0}\n"
          ".status{font-weight:bold}.fail .status{color:#c00}.pass .status{color:#070}\n"
          ".figs{display:flex;gap:1em;align-items:flex-start}\n"
          "figure{flex:1 1 0;margin:.4em 0;min-width:0}\n"
          "figure img{width:100%;border:1px solid #999;image-rendering:pixelated}\n"
          ".none{width:200px;height:60px;border:1px dashed #999;color:#777;text-align:center;"
          "line-height:60px}\n"
          "table.m td{padding:0 .8em 0 0}\n"
          "</style></head>\n",
          f);
    fprintf(f, "<body data-images=\"0\" data-decoded=\"pending\">\n<h1>");
    html_text(f, title);
    char how[160];
    anet_compare_describe(&tol->cmp, how, sizeof how);
    fprintf(f,
            "</h1>\n<p id=\"summary\">%d image%s compared: %d failing, %d within tolerance. "
            "Tolerance: ",
            n, n == 1 ? "" : "s", n_fail, n - n_fail);
    html_text(f, how);
    fprintf(f,
            ", at most %ld differing pixels and %.3g of the pixels, PSNR at least %.1f dB.</p>\n",
            tol->max_diff_pixels, tol->max_diff_fraction, tol->min_psnr);
    /* failing rows first, then the rest, each group in the given order */
    for (int pass = 0; pass < 2 && rc == ANET_OK; pass++)
        for (int i = 0; i < n && rc == ANET_OK; i++) {
            const anet_golden_row *r = &rows[i];
            if (failing(r) != (pass == 0))
                continue;
            char e[64], ac[64], d[64];
            if ((rc = report_image(dir, i, "expected", r->expected, e, sizeof e, err)) != ANET_OK ||
                (rc = report_image(dir, i, "actual", r->actual, ac, sizeof ac, err)) != ANET_OK ||
                (rc = report_image(dir, i, "diff", r->diff, d, sizeof d, err)) != ANET_OK)
                break;
            fprintf(f, "<section class=\"row %s\" data-name=\"", failing(r) ? "fail" : "pass");
            html_text(f, r->name);
            fputs("\">\n<h2>", f);
            html_text(f, r->name);
            fprintf(f, " &mdash; <span class=\"status\">%s</span></h2>\n",
                    anet_golden_status_name(r->item.status));
            if (r->item.why[0] != '\0') {
                fputs("<p>", f);
                html_text(f, r->item.why);
                fputs("</p>\n", f);
            }
            if (r->item.status == ANET_GOLDEN_SAME || r->item.status == ANET_GOLDEN_DIFFERENT) {
                const anet_compare_result *m = &r->item.res;
                fprintf(f,
                        "<table class=\"m\"><tr><td>size</td><td>%d x %d</td></tr>"
                        "<tr><td>differing pixels</td><td>%ld (%.3g%%)</td></tr>"
                        "<tr><td>anti-aliasing pixels</td><td>%ld</td></tr>"
                        "<tr><td>largest channel difference</td><td>%d / 255</td></tr>"
                        "<tr><td>RMSE</td><td>%.4g</td></tr>"
                        "<tr><td>PSNR</td><td>",
                        m->width, m->height, m->n_diff, 100.0 * m->diff_fraction, m->n_aa,
                        m->max_channel_diff, m->rmse);
                if (isinf(m->psnr))
                    fputs("infinite (identical)", f);
                else
                    fprintf(f, "%.2f dB", m->psnr);
                fputs("</td></tr></table>\n", f);
            }
            fputs("<div class=\"figs\">\n", f);
            figure(f, "expected", e);
            figure(f, "actual", ac);
            figure(f, "diff", d);
            fputs("</div>\n</section>\n", f);
        }
    /* the page checks that every image decoded, for a headless browser */
    fputs("<script>\n"
          "window.addEventListener('load', function () {\n"
          "  var imgs = document.images, ok = 0;\n"
          "  for (var i = 0; i < imgs.length; i++)\n"
          "    if (imgs[i].complete && imgs[i].naturalWidth > 0) ok++;\n"
          "  document.body.setAttribute('data-images', String(imgs.length));\n"
          "  document.body.setAttribute('data-decoded', String(ok));\n"
          "});\n"
          "</script>\n</body></html>\n",
          f);
    if (rc != ANET_OK) {
        anet_atomic_abort(&a);
        return rc;
    }
    return anet_atomic_commit(&a, err);
}
