/* CSV tables read back (table.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "io/table.h"

int anet_read_file(const char *path, char **text, anet_error *err)
{
    *text = NULL;
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return errno == ENOENT
                   ? ANET_OK
                   : anet_error_set(err, ANET_EIO, "%s: cannot read: %s", path, strerror(errno));
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    for (size_t got; buf != NULL && (got = fread(buf + n, 1, cap - n - 1, f)) > 0;) {
        n += got;
        if (n + 1 == cap) {
            char *grown = realloc(buf, cap *= 2);
            if (grown == NULL)
                free(buf);
            buf = grown;
        }
    }
    fclose(f);
    if (buf == NULL)
        return anet_error_set(err, ANET_ENOMEM, "out of memory");
    buf[n] = '\0';
    *text = buf;
    return ANET_OK;
}

int anet_table_column(const char *header, const char *name)
{
    size_t len = strlen(name);
    int c = 0;
    for (const char *p = header; p != NULL; c++) {
        if (strncmp(p, name, len) == 0 && (p[len] == ',' || p[len] == '\0'))
            return c;
        p = strchr(p, ',');
        if (p != NULL)
            p++;
    }
    return -1;
}

void anet_table_free(anet_table *t)
{
    for (int i = 0; t->row != NULL && i < t->n_rows; i++)
        free(t->row[i]);
    free(t->row);
    free(t->num);
    free(t->header);
    memset(t, 0, sizeof *t);
}

double anet_table_get(const anet_table *t, int r, int c)
{
    if (r < 0 || r >= t->n_rows || c < 0 || c >= t->n_cols)
        return NAN;
    return t->num[(size_t)r * (size_t)t->n_cols + (size_t)c];
}

void anet_table_text(const anet_table *t, int r, int c, char *buf, size_t n)
{
    if (n == 0)
        return;
    buf[0] = '\0';
    if (r < 0 || r >= t->n_rows || c < 0 || c >= t->n_cols)
        return;
    const char *p = t->row[r];
    for (int j = 0; j < c && p != NULL; j++)
        if ((p = strchr(p, ',')) != NULL)
            p++;
    if (p == NULL)
        return;
    size_t len = strcspn(p, ",");
    if (len >= n)
        len = n - 1;
    memcpy(buf, p, len);
    buf[len] = '\0';
}

int anet_table_read(const char *path, anet_table *t, anet_error *err)
{
    memset(t, 0, sizeof *t);
    char *text = NULL;
    int rc = anet_read_file(path, &text, err);
    if (rc != ANET_OK)
        return rc;
    if (text == NULL)
        return anet_error_set(err, ANET_EIO, "%s: missing", path);
    int lines = 0;
    for (const char *c = text; *c != '\0'; c++)
        lines += *c == '\n';
    char *save = NULL, *line = strtok_r(text, "\n", &save);
    if (line == NULL) {
        free(text);
        return anet_error_set(err, ANET_EIO, "%s: empty", path);
    }
    t->header = strdup(line);
    t->n_cols = 1;
    for (const char *c = line; *c != '\0'; c++)
        t->n_cols += *c == ',';
    t->row = calloc((size_t)lines + 1, sizeof *t->row);
    t->num = calloc(((size_t)lines + 1) * (size_t)t->n_cols, sizeof *t->num);
    if (t->header == NULL || t->row == NULL || t->num == NULL)
        rc = anet_error_set(err, ANET_ENOMEM, "out of memory");
    while (rc == ANET_OK && (line = strtok_r(NULL, "\n", &save)) != NULL) {
        double *v = t->num + (size_t)t->n_rows * (size_t)t->n_cols;
        const char *c = line;
        for (int j = 0; j < t->n_cols; j++) {
            char *end = NULL;
            v[j] = c != NULL ? strtod(c, &end) : NAN;
            if (c == NULL || end == c)
                v[j] = NAN;
            if (c != NULL && (c = strchr(c, ',')) != NULL)
                c++;
        }
        if ((t->row[t->n_rows++] = strdup(line)) == NULL)
            rc = anet_error_set(err, ANET_ENOMEM, "out of memory");
    }
    free(text);
    if (rc != ANET_OK)
        anet_table_free(t);
    return rc;
}
