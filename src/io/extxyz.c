#include "io/extxyz.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

struct anet_xyz_reader {
    FILE *f;
    char path[1100];
    int line;  /* lines read */
    char *buf; /* the line read last */
    size_t cap;
    double *x, *y;
    int cap_nodes;
    char *links_on;
    size_t links_cap;
};

anet_xyz_reader *anet_xyz_open(const char *path, anet_error *err)
{
    anet_xyz_reader *r = calloc(1, sizeof *r);
    if (r == NULL) {
        anet_error_set(err, ANET_ENOMEM, "%s: out of memory", path);
        return NULL;
    }
    snprintf(r->path, sizeof r->path, "%s", path);
    if ((r->f = fopen(path, "r")) == NULL) {
        anet_error_set(err, ANET_EIO, "%s: cannot open: %s", path, strerror(errno));
        free(r);
        return NULL;
    }
    return r;
}

void anet_xyz_close(anet_xyz_reader *r)
{
    if (r == NULL)
        return;
    fclose(r->f);
    free(r->buf);
    free(r->x);
    free(r->y);
    free(r->links_on);
    free(r);
}

/* The next line, its newline removed: its length, or -1 at the end of the
 * file, or -2 with err set. */
static long next_line(anet_xyz_reader *r, anet_error *err)
{
    errno = 0;
    ssize_t n = getline(&r->buf, &r->cap, r->f);
    if (n < 0) {
        if (ferror(r->f))
            anet_error_set(err, errno == ENOMEM ? ANET_ENOMEM : ANET_EIO, "%s:%d: cannot read: %s",
                           r->path, r->line + 1, strerror(errno ? errno : EIO));
        return ferror(r->f) ? -2 : -1;
    }
    r->line++;
    if (n > ANET_XYZ_MAX_LINE) {
        anet_error_set(err, ANET_EINPUT, "%s:%d: a line of %zd bytes: not an extended XYZ file",
                       r->path, r->line, n);
        return -2;
    }
    while (n > 0 && (r->buf[n - 1] == '\n' || r->buf[n - 1] == '\r'))
        r->buf[--n] = '\0';
    return (long)n;
}

/* The whole of s as a finite double into *v: 0, or -1. */
static int number(const char *s, double *v)
{
    char *end;
    errno = 0;
    *v = strtod(s, &end);
    return end != s && *end == '\0' && errno != ERANGE && isfinite(*v) ? 0 : -1;
}

/* What a frame's Properties says of its node lines. */
typedef struct {
    int pos_col; /* first column of pos; -1: none */
    int n_cols;
    int bad_props;
} properties;

/* Parses Properties=name:type:count:...; sets p. */
static void parse_properties(char *v, properties *p)
{
    p->pos_col = -1;
    p->n_cols = 0;
    p->bad_props = 0;
    for (char *save = NULL, *name = strtok_r(v, ":", &save); name != NULL;
         name = strtok_r(NULL, ":", &save)) {
        char *type = strtok_r(NULL, ":", &save), *count = strtok_r(NULL, ":", &save);
        long c = count != NULL ? strtol(count, NULL, 10) : 0;
        if (type == NULL || c < 1 || c > 64) {
            p->bad_props = 1;
            return;
        }
        if (strcmp(name, "pos") == 0 && c >= 2 && (type[0] == 'R' || type[0] == 'r'))
            p->pos_col = p->n_cols;
        p->n_cols += (int)c;
    }
}

/* Keeps links_on's value. 0, or -1 when out of memory. */
static int keep_links(anet_xyz_reader *r, const char *v)
{
    size_t n = strlen(v) + 1;
    if (n > r->links_cap) {
        char *p = realloc(r->links_on, n);
        if (p == NULL)
            return -1;
        r->links_on = p;
        r->links_cap = n;
    }
    memcpy(r->links_on, v, n);
    return 0;
}

/* The comment line in r->buf into fr and p. ANET_OK or the failure. */
static int parse_comment(anet_xyz_reader *r, anet_xyz_frame *fr, properties *p, anet_error *err)
{
    *p = (properties){-1, 0, 0};
    int have_props = 0, have_links = 0;
    for (char *s = r->buf; *s != '\0';) {
        while (isspace((unsigned char)*s))
            s++;
        if (*s == '\0')
            break;
        char *key = s;
        while (*s != '\0' && *s != '=' && !isspace((unsigned char)*s))
            s++;
        char *value = NULL;
        if (*s == '=') {
            *s++ = '\0';
            if (*s == '"') {
                value = ++s;
                while (*s != '\0' && *s != '"')
                    s++;
                if (*s != '"')
                    return anet_error_set(err, ANET_EINPUT,
                                          "%s:%d: an unclosed quote after %s=", r->path, r->line,
                                          key);
            } else {
                value = s;
                while (*s != '\0' && !isspace((unsigned char)*s))
                    s++;
            }
            if (*s != '\0')
                *s++ = '\0';
        } else if (*s != '\0') {
            *s++ = '\0';
        }
        if (value == NULL)
            continue;
        double v;
        if (strcasecmp(key, "Properties") == 0) {
            parse_properties(value, p);
            have_props = 1;
        } else if (strcmp(key, "Time") == 0 && number(value, &v) == 0) {
            fr->time = v;
        } else if (strcmp(key, "step") == 0 && number(value, &v) == 0 && v >= 0 && v < 9e18) {
            fr->step = (int64_t)v;
        } else if (strcmp(key, "force") == 0 && number(value, &v) == 0) {
            fr->force = v;
        } else if (strcmp(key, "links_on") == 0) {
            if (keep_links(r, value) != 0)
                return anet_error_set(err, ANET_ENOMEM, "%s: out of memory", r->path);
            have_links = 1;
        }
    }
    fr->links_on = have_links ? r->links_on : NULL;
    if (!have_props || p->bad_props || p->pos_col < 0)
        return anet_error_set(err, ANET_EINPUT,
                              "%s:%d: %s: every frame's second line needs Properties=...:pos:R:3",
                              r->path, r->line,
                              !have_props    ? "no Properties"
                              : p->bad_props ? "a Properties that is not name:type:count, ..."
                                             : "Properties without pos");
    return ANET_OK;
}

/* The positions of node i from the line in r->buf. */
static int parse_node(anet_xyz_reader *r, const properties *p, int i, anet_error *err)
{
    int col = 0;
    char *save = NULL;
    for (char *f = strtok_r(r->buf, " \t", &save); f != NULL; f = strtok_r(NULL, " \t", &save)) {
        if (col == p->pos_col || col == p->pos_col + 1) {
            double v;
            if (number(f, &v) != 0)
                return anet_error_set(err, ANET_EINPUT,
                                      "%s:%d: node %d: column %d (pos) is not a number: '%.40s'",
                                      r->path, r->line, i, col + 1, f);
            (col == p->pos_col ? r->x : r->y)[i] = v;
        }
        col++;
    }
    if (col < p->n_cols)
        return anet_error_set(err, ANET_EINPUT, "%s:%d: node %d: %d fields, Properties gives %d",
                              r->path, r->line, i, col, p->n_cols);
    return ANET_OK;
}

int anet_xyz_next(anet_xyz_reader *r, anet_xyz_frame *fr, anet_error *err)
{
    long n;
    do /* blank lines between frames are allowed */
        n = next_line(r, err);
    while (n == 0);
    if (n == -1)
        return 0;
    if (n < 0)
        return -1;
    *fr = (anet_xyz_frame){0, r->line, NAN, -1, NAN, NULL, NULL, NULL};
    double count;
    if (number(r->buf, &count) != 0 || count < 1 || count > ANET_XYZ_MAX_NODES ||
        count != floor(count)) {
        anet_error_set(err, ANET_EINPUT,
                       "%s:%d: expected a frame's number of nodes (1 to %d), got '%.40s'", r->path,
                       r->line, ANET_XYZ_MAX_NODES, r->buf);
        return -1;
    }
    fr->n = (int)count;
    if (fr->n > r->cap_nodes) {
        double *x = realloc(r->x, (size_t)fr->n * sizeof *x);
        if (x != NULL)
            r->x = x;
        double *y = x != NULL ? realloc(r->y, (size_t)fr->n * sizeof *y) : NULL;
        if (y == NULL) {
            anet_error_set(err, ANET_ENOMEM, "%s: out of memory for %d nodes", r->path, fr->n);
            return -1;
        }
        r->y = y;
        r->cap_nodes = fr->n;
    }
    properties p;
    if ((n = next_line(r, err)) < 0) {
        if (n == -1)
            anet_error_set(err, ANET_EINPUT, "%s:%d: the file ends after a frame's count", r->path,
                           fr->line);
        return -1;
    }
    if (parse_comment(r, fr, &p, err) != ANET_OK)
        return -1;
    for (int i = 0; i < fr->n; i++) {
        if ((n = next_line(r, err)) < 0) {
            if (n == -1)
                anet_error_set(err, ANET_EINPUT,
                               "%s:%d: the frame of %d nodes begun at line %d ends after %d",
                               r->path, r->line, fr->n, fr->line, i);
            return -1;
        }
        if (parse_node(r, &p, i, err) != ANET_OK)
            return -1;
    }
    fr->x = r->x;
    fr->y = r->y;
    return 1;
}
