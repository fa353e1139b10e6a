/* CSV tables read back: the files the runs and sweeps wrote, combined by
 * the studies (a sweep's ensemble, a figure's parts).
 *
 * A table is a header line and rows of comma-separated fields, each kept
 * as text and as a number (NAN for a field that is not one, such as a
 * pattern's name). Fields hold no quoted commas: the tables read here are
 * anet's own, whose numeric columns never do.
 */
#ifndef ANET_TABLE_H
#define ANET_TABLE_H

#include <stddef.h>

#include "core/error.h"

typedef struct {
    char *header;
    int n_rows, n_cols;
    char **row;  /* n_rows lines, without the newline */
    double *num; /* n_rows x n_cols */
} anet_table;

/* The whole file at path into *text (NULL, and ANET_OK, if it does not
 * exist). ANET_OK, ANET_EIO naming the path, or ANET_ENOMEM. */
int anet_read_file(const char *path, char **text, anet_error *err);

/* Reads the table at path into t. ANET_OK, or ANET_EIO (missing, empty or
 * unreadable, named) or ANET_ENOMEM with err set and t empty. */
int anet_table_read(const char *path, anet_table *t, anet_error *err);

/* The column of name in a header line; -1 if none. */
int anet_table_column(const char *header, const char *name);

/* Row r's value in column c (NAN out of range). */
double anet_table_get(const anet_table *t, int r, int c);

/* Row r's field c as text into buf (empty out of range). */
void anet_table_text(const anet_table *t, int r, int c, char *buf, size_t n);

/* Frees t's contents; a zeroed t is fine. */
void anet_table_free(anet_table *t);

#endif
