/* anet compare EXPECTED.png ACTUAL.png [tolerances] [--diff OUT.png] [--json]
 * (tolerances include --pixelmatch and --blend: pixelmatch's count)
 *
 * Exit 0 within the tolerance, 1 outside it (a size mismatch included), 2
 * for errors (a missing or unreadable file, not a PNG, a truncated PNG, bad
 * options): what a CI job tests. docs/ci.md.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>

#include "cli/cli.h"
#include "compare/golden.h"

/* JSON string: quotes, backslashes and control characters escaped. */
static void json_string(const char *s)
{
    putchar('"');
    for (; *s != '\0'; s++) {
        unsigned char c = (unsigned char)*s;
        if (c == '"' || c == '\\')
            printf("\\%c", c);
        else if (c < 0x20)
            printf("\\u%04x", c);
        else
            putchar(c);
    }
    putchar('"');
}

static void print_json(const char *expected, const char *actual, const anet_golden_item *it,
                       const anet_tolerance *t)
{
    static const char *const status[] = {"same", "different", "size", "missing"};
    const anet_compare_result *r = &it->res;
    printf("{\"expected\": ");
    json_string(expected);
    printf(", \"actual\": ");
    json_string(actual);
    printf(", \"status\": \"%s\", \"pass\": %s, \"why\": ", status[it->status],
           it->status == ANET_GOLDEN_SAME ? "true" : "false");
    json_string(it->why);
    printf(", \"expected_size\": [%d, %d], \"actual_size\": [%d, %d]", it->exp_w, it->exp_h,
           it->act_w, it->act_h);
    if (it->status == ANET_GOLDEN_SAME || it->status == ANET_GOLDEN_DIFFERENT) {
        printf(", \"pixels\": %ld, \"diff_pixels\": %ld, \"aa_pixels\": %ld, "
               "\"diff_fraction\": %.9g, \"max_channel_diff\": %d, \"rmse\": %.9g, \"psnr\": ",
               r->n_pixels, r->n_diff, r->n_aa, r->diff_fraction, r->max_channel_diff, r->rmse);
        if (isinf(r->psnr))
            printf("null");
        else
            printf("%.9g", r->psnr);
    }
    printf(", \"tolerance\": {\"threshold\": %.9g, \"detect_aa\": %s, \"rule\": \"%s\", "
           "\"blend\": \"%s\", \"max_diff_pixels\": %ld, \"max_diff_fraction\": %.9g, "
           "\"min_psnr\": %.9g}}\n",
           t->cmp.threshold, t->cmp.detect_aa ? "true" : "false",
           anet_compare_rule_name(t->cmp.rule), anet_compare_blend_name(t->cmp.blend),
           t->max_diff_pixels, t->max_diff_fraction, t->min_psnr);
}

static void print_text(const char *expected, const char *actual, const anet_golden_item *it,
                       const anet_tolerance *t)
{
    const anet_compare_result *r = &it->res;
    printf("expected: %s (%d x %d)\nactual:   %s (%d x %d)\n", expected, it->exp_w, it->exp_h,
           actual, it->act_w, it->act_h);
    anet_compare_opts plain = anet_compare_defaults();
    if (t->cmp.rule != plain.rule || t->cmp.blend != plain.blend) {
        char how[160];
        anet_compare_describe(&t->cmp, how, sizeof how);
        printf("counted with %s\n", how);
    }
    if (it->status == ANET_GOLDEN_SAME || it->status == ANET_GOLDEN_DIFFERENT) {
        printf("differing pixels: %ld of %ld (%.4g%%), anti-aliasing pixels: %ld\n", r->n_diff,
               r->n_pixels, 100.0 * r->diff_fraction, r->n_aa);
        if (isinf(r->psnr))
            printf("max channel difference: %d/255, RMSE 0, PSNR infinite (identical)\n",
                   r->max_channel_diff);
        else
            printf("max channel difference: %d/255, RMSE %.4g, PSNR %.2f dB\n", r->max_channel_diff,
                   r->rmse, r->psnr);
    }
    if (it->status == ANET_GOLDEN_SAME)
        printf("result: same (within the tolerance)\n");
    else
        printf("result: %s: %s\n", anet_golden_status_name(it->status), it->why);
}

static int usage(anet_error *err)
{
    anet_cli_fail(err);
    return 2;
}

/* Whether paths a and b name one file (the same inode, or the same text
 * when a does not exist yet). */
static int same_file(const char *a, const char *b)
{
    struct stat sa, sb;
    if (stat(a, &sa) != 0 || stat(b, &sb) != 0)
        return strcmp(a, b) == 0;
    return sa.st_dev == sb.st_dev && sa.st_ino == sb.st_ino;
}

int anet_cmd_compare(int argc, char **argv)
{
    anet_error err;
    anet_error_reset(&err);
    anet_tolerance tol = anet_tolerance_defaults();
    const char *files[2] = {NULL, NULL}, *diff = NULL;
    int n_files = 0, json = 0;
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i];
        int t = anet_cli_tolerance_option(argc, argv, &i, &tol, &err);
        if (t < 0)
            return usage(&err);
        if (t > 0)
            continue;
        if (strcmp(a, "--json") == 0) {
            json = 1;
        } else if (strcmp(a, "--diff") == 0 || strncmp(a, "--diff=", 7) == 0) {
            if (a[6] == '=')
                diff = a + 7;
            else if (i + 1 < argc)
                diff = argv[++i];
            if (diff == NULL || diff[0] == '\0') {
                anet_error_set(&err, ANET_EUSAGE, "--diff needs a file");
                return usage(&err);
            }
        } else if (a[0] == '-' && a[1] != '\0') {
            anet_error_set(&err, ANET_EUSAGE, "unknown option '%s' (see `anet help compare`)", a);
            return usage(&err);
        } else if (n_files < 2) {
            files[n_files++] = a;
        } else {
            anet_error_set(&err, ANET_EUSAGE, "compare takes two images, got a third: '%s'", a);
            return usage(&err);
        }
    }
    if (n_files < 2) {
        anet_error_set(&err, ANET_EUSAGE, "compare needs two images: EXPECTED.png ACTUAL.png");
        return usage(&err);
    }
    for (int k = 0; diff != NULL && k < 2; k++)
        if (same_file(diff, files[k])) {
            anet_error_set(&err, ANET_EUSAGE,
                           "--diff %s is the %s image: the diff image would overwrite it; give "
                           "another file",
                           diff, k == 0 ? "expected" : "actual");
            return usage(&err);
        }
    anet_golden_item it;
    if (anet_golden_compare_files(files[0], files[1], &tol, diff, 0, &it, &err) != ANET_OK) {
        fprintf(stderr, "anet: %s\n", err.text);
        return 2;
    }
    if (json)
        print_json(files[0], files[1], &it, &tol);
    else
        print_text(files[0], files[1], &it, &tol);
    return it.status == ANET_GOLDEN_SAME ? 0 : 1;
}
