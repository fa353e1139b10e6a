#include "scene/overlay.h"

#include <inttypes.h>
#include <stdio.h>
#include <string.h>

static const char *const names[] = {"t", "f", "rg", "step", "n_on"};
#define N_NAMES ((int)(sizeof names / sizeof names[0]))

/* The placeholder starting at p (just after '{'): its index, *len the
 * characters up to and including '}'; -1 if none matches. */
static int placeholder(const char *p, size_t *len)
{
    const char *end = strchr(p, '}');
    if (end == NULL)
        return -1;
    size_t n = (size_t)(end - p);
    for (int i = 0; i < N_NAMES; i++)
        if (strlen(names[i]) == n && strncmp(p, names[i], n) == 0) {
            *len = n + 1;
            return i;
        }
    return -1;
}

int anet_overlay_check(const char *tmpl, int *uses_rg, char *why, size_t n)
{
    if (uses_rg != NULL)
        *uses_rg = 0;
    for (const char *p = tmpl; *p != '\0'; p++) {
        if ((p[0] == '{' && p[1] == '{') || (p[0] == '}' && p[1] == '}')) {
            p++;
            continue;
        }
        if (*p == '}') {
            snprintf(why, n, "a '}' without its '{' at character %d (write '}}' for a brace)",
                     (int)(p - tmpl) + 1);
            return -1;
        }
        if (*p != '{')
            continue;
        size_t len = 0;
        int k = placeholder(p + 1, &len);
        if (k < 0) {
            const char *end = strchr(p + 1, '}');
            int shown = end != NULL ? (int)(end - p) + 1 : (int)strlen(p);
            snprintf(why, n,
                     "unknown placeholder '%.*s' at character %d: known are {t}, {f}, {rg}, "
                     "{step}, {n_on} (write '{{' for a brace)",
                     shown > 40 ? 40 : shown, p, (int)(p - tmpl) + 1);
            return -1;
        }
        if (k == 2 && uses_rg != NULL)
            *uses_rg = 1;
        p += len;
    }
    return 0;
}

void anet_overlay_format(const char *tmpl, const anet_overlay_values *v, char *out, size_t n)
{
    size_t k = 0;
    if (n == 0)
        return;
    for (const char *p = tmpl; *p != '\0' && k + 1 < n; p++) {
        char piece[64];
        size_t len = 0;
        int which = -1;
        if ((p[0] == '{' && p[1] == '{') || (p[0] == '}' && p[1] == '}')) {
            out[k++] = *p++;
            continue;
        }
        if (*p == '{')
            which = placeholder(p + 1, &len);
        if (which < 0) {
            out[k++] = *p;
            continue;
        }
        switch (which) {
        case 0:
            snprintf(piece, sizeof piece, "%.1f", v->t);
            break;
        case 1:
            snprintf(piece, sizeof piece, "%.4g", v->f);
            break;
        case 2:
            snprintf(piece, sizeof piece, "%.3f", v->rg);
            break;
        case 3:
            snprintf(piece, sizeof piece, "%" PRId64, v->step);
            break;
        default:
            snprintf(piece, sizeof piece, "%d", v->n_on);
        }
        for (const char *q = piece; *q != '\0' && k + 1 < n; q++)
            out[k++] = *q;
        p += len;
    }
    out[k] = '\0';
}
