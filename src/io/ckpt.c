#include "io/ckpt.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include <zlib.h>

#include "io/csv.h"

#define HEADER 24
static const char magic[8] = {'A', 'N', 'E', 'T', 'C', 'K', 'P', 'T'};

unsigned long anet_crc32(unsigned long crc, const void *p, size_t n)
{
    const unsigned char *b = p;
    while (n > 0) { /* zlib takes a uInt length */
        uInt k = n > 0x40000000u ? 0x40000000u : (uInt)n;
        crc = crc32(crc, b, k);
        b += k;
        n -= k;
    }
    return crc;
}

static void le(unsigned char *out, uint64_t v, int n)
{
    for (int i = 0; i < n; i++)
        out[i] = (unsigned char)(v >> (8 * i));
}

static uint64_t from_le(const unsigned char *in, int n)
{
    uint64_t v = 0;
    for (int i = 0; i < n; i++)
        v |= (uint64_t)in[i] << (8 * i);
    return v;
}

int anet_ckpt_write(const char *path, const anet_blob *payload, anet_error *err)
{
    if (payload->failed)
        return anet_error_set(err, ANET_ENOMEM, "%s: out of memory for the checkpoint", path);
    unsigned char h[HEADER];
    memcpy(h, magic, 8);
    le(h + 8, ANET_CKPT_VERSION, 4);
    le(h + 12, anet_crc32(0, payload->data, payload->len), 4);
    le(h + 16, payload->len, 8);
    anet_atomic a;
    int rc = anet_atomic_open(&a, path, err);
    if (rc != ANET_OK)
        return rc;
    if (fwrite(h, 1, HEADER, a.f) != HEADER ||
        fwrite(payload->data, 1, payload->len, a.f) != payload->len) {
        int e = errno;
        anet_atomic_abort(&a);
        return anet_error_set(err, ANET_EIO, "%s: cannot write: %s", path, strerror(e));
    }
    return anet_atomic_commit(&a, err);
}

int anet_ckpt_parse(const char *name, const unsigned char *file, size_t n, int skip_crc,
                    const unsigned char **payload, size_t *payload_n, anet_error *err)
{
    if (n < 8 || memcmp(file, magic, 8) != 0)
        return anet_error_set(err, ANET_EINPUT,
                              "%s: not an anet checkpoint (it does not begin with ANETCKPT)", name);
    if (n < HEADER)
        return anet_error_set(err, ANET_EINPUT,
                              "%s: truncated checkpoint: %zu bytes, shorter than its %d-byte "
                              "header",
                              name, n, HEADER);
    uint64_t version = from_le(file + 8, 4);
    if (version != ANET_CKPT_VERSION)
        return anet_error_set(err, ANET_EINPUT,
                              "%s: checkpoint format version %llu; this anet (%s) reads "
                              "version %u: finish the run with the anet that began it",
                              name, (unsigned long long)version, ANET_VERSION, ANET_CKPT_VERSION);
    uint64_t len = from_le(file + 16, 8);
    if (len != n - HEADER)
        return anet_error_set(err, ANET_EINPUT,
                              "%s: %s checkpoint: its header gives %llu bytes of data, the file "
                              "holds %zu",
                              name, len > n - HEADER ? "truncated" : "corrupt",
                              (unsigned long long)len, n - HEADER);
    unsigned long crc = anet_crc32(0, file + HEADER, (size_t)len);
    if (!skip_crc && crc != (unsigned long)from_le(file + 12, 4))
        return anet_error_set(err, ANET_EINPUT,
                              "%s: corrupt checkpoint: the checksum of its data does not match "
                              "(CRC-32 %08lx, the header says %08lx)",
                              name, crc, (unsigned long)from_le(file + 12, 4));
    size_t bad = 0;
    if (anet_blob_check_sections(file + HEADER, (size_t)len, &bad) != 0)
        return anet_error_set(err, ANET_EINPUT,
                              "%s: corrupt checkpoint: its section at byte %zu runs past the end",
                              name, bad + HEADER);
    *payload = file + HEADER;
    *payload_n = (size_t)len;
    return ANET_OK;
}

int anet_ckpt_read(const char *path, unsigned char **file, const unsigned char **payload,
                   size_t *payload_n, anet_error *err)
{
    *file = NULL;
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return anet_error_set(err, ANET_EIO, "%s: %s", path,
                              errno == ENOENT ? "no checkpoint there" : strerror(errno));
    struct stat st;
    if (fstat(fileno(f), &st) != 0 || !S_ISREG(st.st_mode)) {
        fclose(f);
        return anet_error_set(err, ANET_EINPUT, "%s: not a regular file", path);
    }
    if ((uint64_t)st.st_size > ANET_CKPT_MAX_BYTES) {
        fclose(f);
        return anet_error_set(err, ANET_EINPUT, "%s: %lld bytes, more than a checkpoint's %llu",
                              path, (long long)st.st_size, ANET_CKPT_MAX_BYTES);
    }
    size_t n = (size_t)st.st_size;
    unsigned char *buf = malloc(n > 0 ? n : 1);
    if (buf == NULL) {
        fclose(f);
        return anet_error_set(err, ANET_ENOMEM, "%s: out of memory", path);
    }
    size_t got = fread(buf, 1, n, f);
    int bad = ferror(f);
    fclose(f);
    if (bad) {
        free(buf);
        return anet_error_set(err, ANET_EIO, "%s: cannot read", path);
    }
    int rc = anet_ckpt_parse(path, buf, got, 0, payload, payload_n, err);
    if (rc != ANET_OK) {
        free(buf);
        return rc;
    }
    *file = buf;
    return ANET_OK;
}
