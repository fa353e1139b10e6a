/* Binary records of tagged sections, for checkpoints.
 *
 * A record is a run of sections, each a 4-byte tag, a 64-bit length and
 * that many bytes. Numbers are stored little-endian whatever the machine
 * (doubles as their IEEE 754 bit patterns), so a record reads the same on
 * every machine. Writing never fails midway: an allocation failure sets
 * `failed` and later calls do nothing. Reading never reads past the end: a
 * short read sets `failed`, fills zeros, and later reads do nothing, so a
 * reader checks `failed` once after reading a section.
 */
#ifndef ANET_BLOB_H
#define ANET_BLOB_H

#include <stddef.h>
#include <stdint.h>

typedef struct {
    unsigned char *data;
    size_t len, cap;
    size_t section; /* offset of the open section's length field; 0: none */
    int failed;     /* out of memory */
} anet_blob;

/* An empty blob (no allocation yet). */
void anet_blob_init(anet_blob *b);

/* Frees the bytes; the blob is empty again. */
void anet_blob_free(anet_blob *b);

void anet_blob_bytes(anet_blob *b, const void *p, size_t n);
void anet_blob_u8(anet_blob *b, unsigned v);
void anet_blob_u32(anet_blob *b, uint32_t v);
void anet_blob_u64(anet_blob *b, uint64_t v);
void anet_blob_i64(anet_blob *b, int64_t v);
void anet_blob_f64(anet_blob *b, double v);
void anet_blob_f64s(anet_blob *b, const double *v, size_t n);

/* Opens a section called tag (4 characters); the next anet_blob_end closes
 * it (sections do not nest). */
void anet_blob_begin(anet_blob *b, const char tag[4]);
void anet_blob_end(anet_blob *b);

/* Reading. */
typedef struct {
    const unsigned char *p;
    size_t len, pos;
    int failed; /* a read went past the end */
} anet_blob_in;

/* A reader of the n bytes at p. */
anet_blob_in anet_blob_reader(const void *p, size_t n);

void anet_blob_get(anet_blob_in *r, void *p, size_t n);
unsigned anet_blob_get_u8(anet_blob_in *r);
uint32_t anet_blob_get_u32(anet_blob_in *r);
uint64_t anet_blob_get_u64(anet_blob_in *r);
int64_t anet_blob_get_i64(anet_blob_in *r);
double anet_blob_get_f64(anet_blob_in *r);
void anet_blob_get_f64s(anet_blob_in *r, double *v, size_t n);

/* Bytes left to read. */
size_t anet_blob_left(const anet_blob_in *r);

/* The sections of a record. ANET_OK when the n bytes at p are a whole run
 * of sections; otherwise the offset of the first bad one into *bad_at and
 * nonzero. */
int anet_blob_check_sections(const void *p, size_t n, size_t *bad_at);

/* A reader of the first section tagged tag in the record of n bytes at p
 * (checked by anet_blob_check_sections), into *out. 1 when found, else 0. */
int anet_blob_section(const void *p, size_t n, const char tag[4], anet_blob_in *out);

#endif
