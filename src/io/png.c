#include "io/png.h"

#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <png.h>

#include "io/csv.h"

/* libpng reports errors through a callback that must not return; ours
 * records the message in a context and longjmps back to the setjmp in
 * encode()/decode(). Each setjmp lives in a helper that keeps nothing it
 * needs after the longjmp in its own locals: whatever must be freed is
 * recorded in a context owned by the caller. */

#define PNG_MAX_PIXELS ((size_t)ANET_PNG_MAX_PIXELS)

#ifndef PNG_USER_WIDTH_MAX
#define PNG_USER_WIDTH_MAX 1000000
#endif
#ifndef PNG_USER_HEIGHT_MAX
#define PNG_USER_HEIGHT_MAX 1000000
#endif

typedef struct {
    FILE *f;
    int io_errno;   /* errno of a failed read or write, 0 if none */
    int oom;        /* an allocation by libpng failed */
    size_t too_big; /* the size of an allocation refused as beyond PNG_MAX_ALLOC; 0: none */
    char msg[256];
    /* read side: owned here until handed to the image */
    unsigned char *rgba;
    png_bytep *rows;
    png_uint_32 width, height;
} png_ctx;

/* Copies s into buf (truncating), control characters replaced by '?', so a
 * message stays on one line. */
static void printable_copy(char *buf, size_t size, const char *s)
{
    snprintf(buf, size, "%s", s);
    for (char *p = buf; *p != '\0'; p++)
        if ((unsigned char)*p < 32 || *p == 127)
            *p = '?';
}

static void copy_message(png_ctx *ctx, const char *msg)
{
    if (ctx->msg[0] == '\0')
        printable_copy(ctx->msg, sizeof ctx->msg, msg != NULL ? msg : "unknown libpng error");
}

static void on_error(png_structp png, png_const_charp msg)
{
    copy_message(png_get_error_ptr(png), msg);
    png_longjmp(png, 1);
}

static void on_warning(png_structp png, png_const_charp msg)
{
    /* warnings (e.g. a bad CRC in an ancillary chunk, which libpng skips)
     * are not failures, and library code never prints */
    (void)png;
    (void)msg;
}

/* The largest single allocation libpng may make for anet: its row buffers
 * and chunks are far smaller. A small file claiming a huge chunk (found by
 * tests/fuzz.sh: a tEXt of 2 GB in 14 kB, which libpng allocated before
 * reading) is refused instead. */
#define PNG_MAX_ALLOC ((size_t)64 << 20)

static png_voidp on_malloc(png_structp png, png_alloc_size_t size)
{
    png_ctx *ctx = png_get_mem_ptr(png);
    if (size > PNG_MAX_ALLOC) {
        if (ctx != NULL)
            ctx->too_big = size;
        return NULL;
    }
    void *p = malloc(size);
    if (p == NULL && ctx != NULL)
        ctx->oom = 1;
    return p;
}

static void on_free(png_structp png, png_voidp p)
{
    (void)png;
    free(p);
}

/* ---------------------------------------------------------------- writing */

static void write_data(png_structp png, png_bytep data, size_t n)
{
    png_ctx *ctx = png_get_io_ptr(png);
    errno = 0;
    if (fwrite(data, 1, n, ctx->f) != n) {
        ctx->io_errno = errno != 0 ? errno : EIO;
        png_error(png, "write failed");
    }
}

static void flush_data(png_structp png)
{
    png_ctx *ctx = png_get_io_ptr(png);
    errno = 0;
    if (fflush(ctx->f) != 0) {
        ctx->io_errno = errno != 0 ? errno : EIO;
        png_error(png, "write failed");
    }
}

/* Key rules of PNG's tEXt: 1-79 Latin-1 printable characters, no leading,
 * trailing or consecutive spaces (libpng would otherwise rewrite the key). */
static const char *key_problem(const char *key)
{
    if (key == NULL)
        return "missing";
    size_t n = strlen(key);
    if (n < 1 || n > 79)
        return "must be 1-79 characters";
    if (key[0] == ' ' || key[n - 1] == ' ')
        return "has a leading or trailing space";
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)key[i];
        if (c < 32 || (c > 126 && c < 161))
            return "has a character that is not printable Latin-1";
        if (c == ' ' && key[i + 1] == ' ')
            return "has consecutive spaces";
    }
    return NULL;
}

static int encode(png_structp png, png_infop info, png_ctx *ctx, png_bytep *rows, int width,
                  int height, int channels, png_textp text, int n_text)
{
    if (setjmp(png_jmpbuf(png)))
        return -1;
    png_set_write_fn(png, ctx, write_data, flush_data);
    png_set_IHDR(png, info, (png_uint_32)width, (png_uint_32)height, 8,
                 channels == 4 ? PNG_COLOR_TYPE_RGBA : PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE,
                 PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    if (n_text > 0)
        png_set_text(png, info, text, n_text);
    png_write_info(png, info);
    png_write_image(png, rows);
    png_write_end(png, info);
    flush_data(png);
    return 0;
}

int anet_png_write(const char *path, const unsigned char *pixels, int width, int height, int stride,
                   int channels, const anet_png_text *text, int n_text, anet_error *err)
{
    if (path == NULL || path[0] == '\0')
        return anet_error_set(err, ANET_EINPUT, "PNG: no output path");
    if (strlen(path) >= sizeof((anet_atomic *)NULL)->path)
        return anet_error_set(err, ANET_EINPUT, "%.64s...: path too long", path);
    if (pixels == NULL)
        return anet_error_set(err, ANET_EINPUT, "%s: no pixels", path);
    if (width < 1 || height < 1 || width > PNG_USER_WIDTH_MAX || height > PNG_USER_HEIGHT_MAX)
        return anet_error_set(err, ANET_EINPUT, "%s: bad image size %d x %d (1 to %d each)", path,
                              width, height, PNG_USER_WIDTH_MAX);
    if (channels != 3 && channels != 4)
        return anet_error_set(err, ANET_EINPUT, "%s: %d channels (3: RGB or 4: RGBA)", path,
                              channels);
    if ((long long)stride < (long long)width * channels)
        return anet_error_set(err, ANET_EINPUT, "%s: stride %d is less than width * channels = %d",
                              path, stride, width * channels);
    if (n_text < 0 || (n_text > 0 && text == NULL))
        return anet_error_set(err, ANET_EINPUT, "%s: bad text chunk list", path);
    for (int i = 0; i < n_text; i++) {
        const char *why = key_problem(text[i].key);
        if (why == NULL && text[i].value == NULL)
            why = "no value";
        if (why != NULL) {
            char shown[100];
            printable_copy(shown, sizeof shown, text[i].key != NULL ? text[i].key : "");
            return anet_error_set(err, ANET_EINPUT, "%s: text key '%s': %s", path, shown, why);
        }
    }

    int rc = ANET_OK;
    png_ctx ctx;
    memset(&ctx, 0, sizeof ctx);
    anet_atomic out;
    memset(&out, 0, sizeof out);
    png_structp png = NULL;
    png_infop info = NULL;
    png_bytep *rows = malloc((size_t)height * sizeof *rows);
    png_textp ptext = n_text > 0 ? calloc((size_t)n_text, sizeof *ptext) : NULL;
    if (rows == NULL || (n_text > 0 && ptext == NULL)) {
        rc = anet_error_set(err, ANET_ENOMEM, "%s: out of memory", path);
        goto fail;
    }
    for (int r = 0; r < height; r++)
        rows[r] = (png_bytep)(pixels + (size_t)r * (size_t)stride);
    for (int i = 0; i < n_text; i++) {
        ptext[i].compression = PNG_TEXT_COMPRESSION_NONE;
        ptext[i].key = text[i].key;
        ptext[i].text = text[i].value;
        ptext[i].text_length = strlen(text[i].value);
    }

    rc = anet_atomic_open(&out, path, err);
    if (rc != ANET_OK)
        goto fail;
    ctx.f = out.f;
    png = png_create_write_struct_2(PNG_LIBPNG_VER_STRING, &ctx, on_error, on_warning, &ctx,
                                    on_malloc, on_free);
    if (png != NULL)
        info = png_create_info_struct(png);
    if (png == NULL || info == NULL) {
        rc = anet_error_set(err, ANET_ENOMEM,
                            "%s: cannot set up libpng (out of memory or a libpng version mismatch)",
                            path);
        goto fail;
    }
    if (encode(png, info, &ctx, rows, width, height, channels, ptext, n_text) != 0) {
        if (ctx.io_errno != 0)
            rc =
                anet_error_set(err, ANET_EIO, "%s: cannot write: %s", path, strerror(ctx.io_errno));
        else if (ctx.oom)
            rc = anet_error_set(err, ANET_ENOMEM, "%s: out of memory", path);
        else
            rc = anet_error_set(err, ANET_EIO, "%s: cannot write PNG: %s", path, ctx.msg);
        goto fail;
    }
    rc = anet_atomic_commit(&out, err);
fail:
    png_destroy_write_struct(&png, &info); /* no-op when png is NULL */
    anet_atomic_abort(&out);               /* no-op after a commit */
    free(ptext);
    free(rows);
    return rc;
}

/* ---------------------------------------------------------------- reading */

static void read_data(png_structp png, png_bytep data, size_t n)
{
    png_ctx *ctx = png_get_io_ptr(png);
    errno = 0;
    size_t got = fread(data, 1, n, ctx->f);
    if (got == n)
        return;
    if (ferror(ctx->f)) {
        ctx->io_errno = errno != 0 ? errno : EIO;
        png_error(png, "read failed");
    }
    png_error(png, "unexpected end of file");
}

/* Reads the header, sets the transformations to 8-bit RGBA, allocates the
 * pixels (into ctx) and decodes them and the chunks after them. 0 on
 * success, -1 after a libpng error (message in ctx), -2 when out of memory,
 * -3 when the image is too large. */
static int decode(png_structp png, png_infop info, png_ctx *ctx)
{
    if (setjmp(png_jmpbuf(png)))
        return -1;
    png_set_read_fn(png, ctx, read_data);
    png_set_sig_bytes(png, 8);
    png_read_info(png, info);

    png_uint_32 w = png_get_image_width(png, info);
    png_uint_32 h = png_get_image_height(png, info);
    int color = png_get_color_type(png, info);
    int depth = png_get_bit_depth(png, info);
    int has_trns = png_get_valid(png, info, PNG_INFO_tRNS) != 0;
    ctx->width = w;
    ctx->height = h;
    if ((size_t)w * h > PNG_MAX_PIXELS)
        return -3;

    png_set_expand(png);  /* palette to RGB, gray below 8 bits to 8, tRNS to alpha */
    png_set_packing(png); /* (expand already unpacks; harmless) */
    if (depth == 16)
        png_set_strip_16(png);
    if (color == PNG_COLOR_TYPE_GRAY || color == PNG_COLOR_TYPE_GRAY_ALPHA)
        png_set_gray_to_rgb(png);
    if ((color & PNG_COLOR_MASK_ALPHA) == 0 && !has_trns)
        png_set_add_alpha(png, 0xff, PNG_FILLER_AFTER);
    png_set_interlace_handling(png);
    png_read_update_info(png, info);
    if (png_get_bit_depth(png, info) != 8 || png_get_channels(png, info) != 4 ||
        png_get_rowbytes(png, info) != (size_t)w * 4)
        png_error(png, "cannot convert to 8-bit RGBA");

    ctx->rgba = malloc((size_t)w * h * 4);
    ctx->rows = malloc((size_t)h * sizeof *ctx->rows);
    if (ctx->rgba == NULL || ctx->rows == NULL)
        return -2;
    for (png_uint_32 r = 0; r < h; r++)
        ctx->rows[r] = ctx->rgba + (size_t)r * w * 4;
    png_read_image(png, ctx->rows);
    png_read_end(png, info); /* text chunks after the image go into info too */
    return 0;
}

static char *dup_string(const char *s, size_t n)
{
    char *d = malloc(n + 1);
    if (d != NULL) {
        memcpy(d, s, n);
        d[n] = '\0';
    }
    return d;
}

/* Copies the text chunks of info into img. ANET_OK or ANET_ENOMEM. */
static int copy_text(png_structp png, png_infop info, anet_png_image *img)
{
    png_textp t = NULL;
    int n = 0;
    png_get_text(png, info, &t, &n);
    if (n <= 0 || t == NULL)
        return ANET_OK;
    img->text = calloc((size_t)n, sizeof *img->text);
    if (img->text == NULL)
        return ANET_ENOMEM;
    for (int i = 0; i < n; i++) {
        const char *value = t[i].text != NULL ? t[i].text : "";
        size_t len = strlen(value);
        img->text[i].key = dup_string(t[i].key, strlen(t[i].key));
        img->text[i].value = dup_string(value, len);
        img->n_text = i + 1;
        if (img->text[i].key == NULL || img->text[i].value == NULL)
            return ANET_ENOMEM;
    }
    return ANET_OK;
}

int anet_png_read(const char *path, anet_png_image *img, anet_error *err)
{
    memset(img, 0, sizeof *img);
    if (path == NULL || path[0] == '\0')
        return anet_error_set(err, ANET_EINPUT, "PNG: no input path");

    int rc = ANET_OK;
    png_ctx ctx;
    memset(&ctx, 0, sizeof ctx);
    png_structp png = NULL;
    png_infop info = NULL;
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return anet_error_set(err, ANET_EIO, "%s: cannot open: %s", path, strerror(errno));

    unsigned char sig[8];
    errno = 0;
    size_t n = fread(sig, 1, sizeof sig, f);
    if (n < sizeof sig && ferror(f)) {
        rc = anet_error_set(err, ANET_EIO, "%s: cannot read: %s", path,
                            strerror(errno != 0 ? errno : EIO));
        goto fail;
    }
    if (n == 0 || png_sig_cmp(sig, 0, n) != 0) {
        rc = anet_error_set(err, ANET_EINPUT, "%s: not a PNG file", path);
        goto fail;
    }
    if (n < sizeof sig) {
        rc = anet_error_set(err, ANET_EINPUT,
                            "%s: truncated or corrupt PNG: file ends inside the signature", path);
        goto fail;
    }

    ctx.f = f;
    png = png_create_read_struct_2(PNG_LIBPNG_VER_STRING, &ctx, on_error, on_warning, &ctx,
                                   on_malloc, on_free);
    if (png != NULL)
        info = png_create_info_struct(png);
    if (png == NULL || info == NULL) {
        rc = anet_error_set(err, ANET_ENOMEM,
                            "%s: cannot set up libpng (out of memory or a libpng version mismatch)",
                            path);
        goto fail;
    }
    /* a small file must not make libpng allocate without bound: ancillary
     * chunks (and their decompressed text) of at most 16 MiB, at most 1000
     * of them, and no allocation beyond PNG_MAX_ALLOC (on_malloc) */
    png_set_chunk_malloc_max(png, (png_alloc_size_t)16 << 20);
    png_set_chunk_cache_max(png, 1000);
    int d = decode(png, info, &ctx);
    if (d != 0 && ctx.too_big != 0)
        rc = anet_error_set(err, ANET_EINPUT,
                            "%s: truncated or corrupt PNG: a chunk of %zu bytes, beyond the %zu "
                            "anet reads",
                            path, ctx.too_big, PNG_MAX_ALLOC);
    else if (d == -1 && ctx.io_errno != 0)
        rc = anet_error_set(err, ANET_EIO, "%s: cannot read: %s", path, strerror(ctx.io_errno));
    else if (d == -2 || (d == -1 && ctx.oom))
        rc = anet_error_set(err, ANET_ENOMEM, "%s: out of memory", path);
    else if (d == -3)
        rc = anet_error_set(err, ANET_EINPUT,
                            "%s: image too large (%lu x %lu pixels): at most %lu pixels (8192 x "
                            "8192, the largest image anet writes)",
                            path, (unsigned long)ctx.width, (unsigned long)ctx.height,
                            (unsigned long)ANET_PNG_MAX_PIXELS);
    else if (d != 0)
        rc = anet_error_set(err, ANET_EINPUT, "%s: truncated or corrupt PNG: %s", path, ctx.msg);
    if (rc != ANET_OK)
        goto fail;

    img->width = (int)ctx.width;
    img->height = (int)ctx.height;
    img->rgba = ctx.rgba;
    ctx.rgba = NULL;
    if (copy_text(png, info, img) != ANET_OK) {
        rc = anet_error_set(err, ANET_ENOMEM, "%s: out of memory", path);
        goto fail;
    }
fail:
    png_destroy_read_struct(&png, &info, NULL); /* no-op when png is NULL */
    free(ctx.rows);
    free(ctx.rgba);
    fclose(f);
    if (rc != ANET_OK)
        anet_png_image_free(img);
    return rc;
}

void anet_png_image_free(anet_png_image *img)
{
    if (img == NULL)
        return;
    for (int i = 0; i < img->n_text; i++) {
        free(img->text[i].key);
        free(img->text[i].value);
    }
    free(img->text);
    free(img->rgba);
    memset(img, 0, sizeof *img);
}
