#include "core/blob.h"

#include <stdlib.h>
#include <string.h>

void anet_blob_init(anet_blob *b)
{
    memset(b, 0, sizeof *b);
}

void anet_blob_free(anet_blob *b)
{
    free(b->data);
    anet_blob_init(b);
}

void anet_blob_bytes(anet_blob *b, const void *p, size_t n)
{
    if (b->failed || n == 0)
        return;
    if (b->len + n > b->cap) {
        size_t cap = b->cap ? b->cap : 4096;
        while (cap < b->len + n)
            cap *= 2;
        unsigned char *d = realloc(b->data, cap);
        if (d == NULL) {
            b->failed = 1;
            return;
        }
        b->data = d;
        b->cap = cap;
    }
    memcpy(b->data + b->len, p, n);
    b->len += n;
}

static void put_le(anet_blob *b, uint64_t v, int n)
{
    unsigned char c[8];
    for (int i = 0; i < n; i++)
        c[i] = (unsigned char)(v >> (8 * i));
    anet_blob_bytes(b, c, (size_t)n);
}

void anet_blob_u8(anet_blob *b, unsigned v)
{
    put_le(b, v, 1);
}

void anet_blob_u32(anet_blob *b, uint32_t v)
{
    put_le(b, v, 4);
}

void anet_blob_u64(anet_blob *b, uint64_t v)
{
    put_le(b, v, 8);
}

void anet_blob_i64(anet_blob *b, int64_t v)
{
    put_le(b, (uint64_t)v, 8);
}

void anet_blob_f64(anet_blob *b, double v)
{
    uint64_t u;
    memcpy(&u, &v, sizeof u);
    put_le(b, u, 8);
}

void anet_blob_f64s(anet_blob *b, const double *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        anet_blob_f64(b, v[i]);
}

void anet_blob_begin(anet_blob *b, const char tag[4])
{
    anet_blob_bytes(b, tag, 4);
    b->section = b->len;
    anet_blob_u64(b, 0);
}

void anet_blob_end(anet_blob *b)
{
    if (b->failed || b->section == 0)
        return;
    uint64_t n = b->len - b->section - 8;
    for (int i = 0; i < 8; i++)
        b->data[b->section + i] = (unsigned char)(n >> (8 * i));
    b->section = 0;
}

anet_blob_in anet_blob_reader(const void *p, size_t n)
{
    return (anet_blob_in){p, n, 0, 0};
}

void anet_blob_get(anet_blob_in *r, void *p, size_t n)
{
    if (r->failed || n > r->len - r->pos) {
        r->failed = 1;
        memset(p, 0, n);
        return;
    }
    memcpy(p, r->p + r->pos, n);
    r->pos += n;
}

static uint64_t get_le(anet_blob_in *r, int n)
{
    unsigned char c[8];
    anet_blob_get(r, c, (size_t)n);
    uint64_t v = 0;
    for (int i = 0; i < n; i++)
        v |= (uint64_t)c[i] << (8 * i);
    return v;
}

unsigned anet_blob_get_u8(anet_blob_in *r)
{
    return (unsigned)get_le(r, 1);
}

uint32_t anet_blob_get_u32(anet_blob_in *r)
{
    return (uint32_t)get_le(r, 4);
}

uint64_t anet_blob_get_u64(anet_blob_in *r)
{
    return get_le(r, 8);
}

int64_t anet_blob_get_i64(anet_blob_in *r)
{
    return (int64_t)get_le(r, 8);
}

double anet_blob_get_f64(anet_blob_in *r)
{
    uint64_t u = get_le(r, 8);
    double v;
    memcpy(&v, &u, sizeof v);
    return v;
}

void anet_blob_get_f64s(anet_blob_in *r, double *v, size_t n)
{
    for (size_t i = 0; i < n; i++)
        v[i] = anet_blob_get_f64(r);
}

size_t anet_blob_left(const anet_blob_in *r)
{
    return r->len - r->pos;
}

/* The section at r's position: its tag and a reader of its bytes; 0 at
 * the end or when it does not fit. */
static int next_section(anet_blob_in *r, char tag[4], anet_blob_in *body)
{
    if (anet_blob_left(r) < 12)
        return 0;
    anet_blob_get(r, tag, 4);
    uint64_t n = anet_blob_get_u64(r);
    if (n > anet_blob_left(r))
        return 0;
    *body = anet_blob_reader(r->p + r->pos, (size_t)n);
    r->pos += (size_t)n;
    return 1;
}

int anet_blob_check_sections(const void *p, size_t n, size_t *bad_at)
{
    anet_blob_in r = anet_blob_reader(p, n), body;
    char tag[4];
    for (;;) {
        size_t at = r.pos;
        if (anet_blob_left(&r) == 0)
            return 0;
        if (!next_section(&r, tag, &body)) {
            *bad_at = at;
            return 1;
        }
    }
}

int anet_blob_section(const void *p, size_t n, const char tag[4], anet_blob_in *out)
{
    anet_blob_in r = anet_blob_reader(p, n), body;
    char t[4];
    while (next_section(&r, t, &body))
        if (memcmp(t, tag, 4) == 0) {
            *out = body;
            return 1;
        }
    return 0;
}
