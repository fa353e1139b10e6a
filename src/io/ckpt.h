/* Checkpoint files: a record of tagged sections (core/blob.h) behind a
 * header that says what the file is and lets a reader trust it.
 *
 *   bytes 0-7    "ANETCKPT"
 *   bytes 8-11   format version (ANET_CKPT_VERSION), little-endian
 *   bytes 12-15  CRC-32 (zlib's) of the payload
 *   bytes 16-23  payload length
 *   bytes 24-    the payload: sections, to the end of the file
 *
 * Written atomically (io/csv.h's anet_atomic: a temporary, fsync, rename,
 * the folder synced), so a checkpoint on disk is always a whole one.
 */
#ifndef ANET_CKPT_H
#define ANET_CKPT_H

#include <stddef.h>

#include "core/blob.h"
#include "core/error.h"

#define ANET_CKPT_VERSION 1u
/* The largest checkpoint read (positions and samples of sheets far beyond
 * the study's): 1 GiB. */
#define ANET_CKPT_MAX_BYTES (1ull << 30)

/* Writes payload's sections as the checkpoint at path. ANET_OK, ANET_ENOMEM
 * (payload->failed) or ANET_EIO. */
int anet_ckpt_write(const char *path, const anet_blob *payload, anet_error *err);

/* Checks the n bytes of a checkpoint file (name for messages): the magic,
 * the version, the length, the checksum (unless skip_crc, for fuzzing the
 * readers behind it) and that the payload is a whole run of sections; on
 * success *payload, *payload_n point into file. ANET_OK or ANET_EINPUT
 * naming what is wrong ("NAME: not an anet checkpoint", "... truncated",
 * "... corrupt: checksum", "... version"). */
int anet_ckpt_parse(const char *name, const unsigned char *file, size_t n, int skip_crc,
                    const unsigned char **payload, size_t *payload_n, anet_error *err);

/* Reads and checks (anet_ckpt_parse) the checkpoint at path into *file (free
 * it), its payload at *payload. ANET_OK, ANET_EIO (cannot read; missing: errno
 * ENOENT is told as "no checkpoint"), ANET_EINPUT, ANET_ENOMEM. */
int anet_ckpt_read(const char *path, unsigned char **file, const unsigned char **payload,
                   size_t *payload_n, anet_error *err);

/* zlib's CRC-32 of n bytes, continuing from crc (0 to start). */
unsigned long anet_crc32(unsigned long crc, const void *p, size_t n);

#endif
