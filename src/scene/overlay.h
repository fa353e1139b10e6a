/* The text overlay of snapshots and movie frames: a template whose
 * placeholders are replaced by the frame's values (docs/scenes.md,
 * "Text overlay"):
 *
 *   {t}     simulated time, 1 decimal       ("t = {t}" -> "t = 1250.0")
 *   {f}     the force value f (K b), as %.4g
 *   {rg}    radius of gyration Rg (b), 3 decimals
 *   {step}  the step number
 *   {n_on}  active links ON
 *   {{ }}   literal braces
 *
 * Fixed decimals keep the text from jittering between movie frames.
 */
#ifndef ANET_OVERLAY_H
#define ANET_OVERLAY_H

#include <stddef.h>
#include <stdint.h>

#define ANET_OVERLAY_MAX 256 /* template length, terminator included */

typedef struct {
    double t, f, rg;
    int64_t step;
    int n_on;
} anet_overlay_values;

/* 0 if tmpl is a valid template (only known placeholders, braces paired);
 * else -1 with why (size n) saying what is wrong. *uses_rg (may be NULL)
 * tells whether {rg} appears. */
int anet_overlay_check(const char *tmpl, int *uses_rg, char *why, size_t n);

/* The text of a valid template with v's values, truncated to n - 1 bytes. */
void anet_overlay_format(const char *tmpl, const anet_overlay_values *v, char *out, size_t n);

#endif
