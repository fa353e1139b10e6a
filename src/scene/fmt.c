/* Small text helpers of the scene layer: bounded concatenation, numbers in
 * their shortest exact form, user strings quoted for messages, a
 * growable text buffer, and a trajectory's format from its file's name.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "scene/schema.h"

/* Appends src to dst (capacity n), truncating. */
void sc_cat(char *dst, size_t n, const char *src)
{
    size_t len = strlen(dst);
    size_t add = strlen(src);
    if (len + 1 >= n)
        return;
    if (add > n - len - 1)
        add = n - len - 1;
    memcpy(dst + len, src, add);
    dst[len + add] = '\0';
}

/* dst = a "." b (just b when a is empty). */
void sc_join(char *dst, size_t n, const char *a, const char *b)
{
    dst[0] = '\0';
    sc_cat(dst, n, a);
    if (a[0] != '\0')
        sc_cat(dst, n, ".");
    sc_cat(dst, n, b);
}

/* Shortest text that reads back as exactly v; with as_float, it always has
 * a '.' or an exponent so that libconfig reads a float. */
void sc_fmt_num(char *buf, size_t n, double v, int as_float)
{
    int prec = 1;
    char e[40];
    for (; prec < 17; prec++) {
        snprintf(e, sizeof e, "%.*e", prec - 1, v);
        if (strtod(e, NULL) == v)
            break;
    }
    snprintf(e, sizeof e, "%.*e", prec - 1, v);
    int x = atoi(strchr(e, 'e') ? strchr(e, 'e') + 1 : "0");
    if (!isfinite(v) || v == 0) {
        snprintf(buf, n, "%g", v);
    } else if (x >= -5 && x < 16) {
        /* plain decimals with the same significant digits: 2000, not 2e+03 */
        snprintf(buf, n, "%.*f", prec - 1 - x > 0 ? prec - 1 - x : 0, v);
    } else {
        /* 1e-09 -> 1e-9 */
        char *p = strchr(e, 'e');
        char *q = p + 1;
        size_t m = (size_t)(p - e) + 1;
        if (*q == '+')
            q++;
        else if (*q == '-')
            e[m++] = *q++;
        while (*q == '0' && q[1] != '\0')
            q++;
        memmove(e + m, q, strlen(q) + 1);
        snprintf(buf, n, "%s", e);
    }
    if (strtod(buf, NULL) != v && isfinite(v))
        snprintf(buf, n, "%.17g", v);
    if (as_float && isfinite(v) && strpbrk(buf, ".e") == NULL)
        sc_cat(buf, n, ".0");
}

/* A user-given string quoted for a message: control characters escaped,
 * long strings cut. */
void sc_quote(char *dst, size_t n, const char *s)
{
    size_t j = 0;
    if (n < 8)
        return;
    dst[j++] = '"';
    for (size_t i = 0; s[i] != '\0' && j + 6 < n; i++) {
        unsigned char ch = (unsigned char)s[i];
        if (i >= 60) {
            memcpy(dst + j, "...", 3);
            j += 3;
            break;
        }
        if (ch < 0x20 || ch == 0x7f) {
            snprintf(dst + j, n - j, "\\x%02x", ch);
            j += 4;
        } else {
            dst[j++] = (char)ch;
        }
    }
    dst[j++] = '"';
    dst[j] = '\0';
}

void sc_buf_add(buf *b, const char *s, size_t n)
{
    if (b->oom)
        return;
    if (b->n + n + 1 > b->cap) {
        size_t cap = b->cap ? b->cap : 256;
        while (b->n + n + 1 > cap)
            cap *= 2;
        char *p = realloc(b->p, cap);
        if (p == NULL) {
            b->oom = 1;
            return;
        }
        b->p = p;
        b->cap = cap;
    }
    memcpy(b->p + b->n, s, n);
    b->n += n;
    b->p[b->n] = '\0';
}

void sc_buf_str(buf *b, const char *s)
{
    sc_buf_add(b, s, strlen(s));
}

anet_traj_format anet_scene_trajectory_format(const anet_scene_trajectory *t)
{
    if (t->format != ANET_TRAJ_AUTO)
        return (anet_traj_format)t->format;
    size_t n = strlen(t->file);
    int h5 = (n > 3 && strcmp(t->file + n - 3, ".h5") == 0) ||
             (n > 5 && strcmp(t->file + n - 5, ".h5md") == 0);
    return h5 ? ANET_TRAJ_H5MD : ANET_TRAJ_EXTXYZ;
}
