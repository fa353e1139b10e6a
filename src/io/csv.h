/* Output files that never show a half-written state.
 *
 * Streamed CSV (anet_csv): opened under its final name; each row is
 * formatted into memory first and written and flushed whole, so a reader
 * watching a long run sees only complete rows.
 * Whole files (anet_atomic): written under "<path>.tmp-<pid>" and renamed onto
 * the path by anet_atomic_commit; anet_atomic_abort removes the temporary.
 */
#ifndef ANET_CSV_H
#define ANET_CSV_H

#include <stdio.h>

#include "core/error.h"

typedef struct anet_csv anet_csv;

/* Creates path (truncating) and writes the header line (NULL: none). NULL
 * with err (ANET_EIO naming the path) on failure. */
anet_csv *anet_csv_open(const char *path, const char *header, anet_error *err);

/* Where a streamed CSV stands: its bytes of whole rows and their CRC-32. */
typedef struct {
    long long size;
    unsigned long crc;
} anet_csv_cursor;

/* Reopens the CSV a run wrote up to its checkpoint, at cursor at: the file
 * must begin with exactly those bytes (size and CRC-32; else ANET_EINPUT:
 * it was changed), and is cut back to them, later rows to be appended.
 * NULL with err set on failure. */
anet_csv *anet_csv_resume(const char *path, const anet_csv_cursor *at, anet_error *err);

/* Appends n bytes of whole lines at once (a block of rows, as a frame of
 * a trajectory), all or nothing, as anet_csv_row. ANET_OK or ANET_EIO. */
int anet_csv_text(anet_csv *csv, const char *text, size_t n, anet_error *err);

/* Puts the rows written so far on the disk (fsync) and says where the
 * file stands. ANET_OK or ANET_EIO. */
int anet_csv_sync(anet_csv *csv, anet_csv_cursor *at, anet_error *err);

/* Appends one row (printf format, without the newline). ANET_OK or ANET_EIO. */
int anet_csv_row(anet_csv *csv, anet_error *err, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/* Writes v as one CSV field: as it is, or in double quotes (quotes
 * doubled) when it holds a comma, a quote, a space or a tab. */
void anet_csv_field(FILE *f, const char *v);

/* Closes; returns ANET_EIO if the final flush failed. NULL is a no-op. */
int anet_csv_close(anet_csv *csv, anet_error *err);

typedef struct {
    FILE *f;
    char path[1100];
    char tmp[1200];
} anet_atomic;

/* Opens a temporary beside path for writing. ANET_OK or ANET_EIO. */
int anet_atomic_open(anet_atomic *a, const char *path, anet_error *err);

/* Closes the temporary and renames it onto the path. ANET_OK or ANET_EIO
 * (the temporary is removed then). */
int anet_atomic_commit(anet_atomic *a, anet_error *err);

/* Closes and removes the temporary; safe on an unopened or committed file. */
void anet_atomic_abort(anet_atomic *a);

/* Creates directory path and its parents as needed. ANET_OK or ANET_EIO. */
int anet_mkdirs(const char *path, anet_error *err);

#endif
