/* PNG writing and reading: round trips, strides, failures that leave no file,
 * truncated and corrupt input, and every colour type and bit depth libpng can
 * write decoded to 8-bit RGBA. */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <png.h>

#include "core/error.h"
#include "core/status.h"
#include "io/png.h"
#include "testutil.h"

static char tmpdir[256];

static int setup(void **state)
{
    (void)state;
    return scratch_make(tmpdir, "test_png");
}

static int teardown(void **state)
{
    (void)state;
    return scratch_remove(tmpdir);
}

/* tmpdir/name (static buffer, one of several in rotation). */
static const char *tmp_path(const char *name)
{
    return scratch_path(tmpdir, name);
}

static unsigned char *read_bytes(const char *path, size_t *n)
{
    FILE *f = fopen(path, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    long len = ftell(f);
    assert_true(len > 0);
    rewind(f);
    unsigned char *buf = malloc((size_t)len);
    assert_non_null(buf);
    assert_int_equal(fread(buf, 1, (size_t)len, f), (size_t)len);
    fclose(f);
    *n = (size_t)len;
    return buf;
}

static void write_bytes(const char *path, const void *buf, size_t n)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(buf, 1, n, f), n);
    assert_int_equal(fclose(f), 0);
}

/* A reproducible pattern: channel c of pixel (x, y). */
static unsigned char pattern(int x, int y, int c)
{
    return (unsigned char)(x * 37 + y * 91 + c * 53 + ((x * y) & 7) * 11);
}

/* width x height pixels of the pattern, `channels` each, rows `stride` bytes
 * apart; padding bytes are 0xAB. */
static unsigned char *make_pixels(int width, int height, int channels, int stride)
{
    unsigned char *p = malloc((size_t)stride * height);
    assert_non_null(p);
    memset(p, 0xAB, (size_t)stride * height);
    for (int y = 0; y < height; y++)
        for (int x = 0; x < width; x++)
            for (int c = 0; c < channels; c++)
                p[(size_t)y * stride + x * channels + c] = pattern(x, y, c);
    return p;
}

/* Checks img against the pattern (alpha 255 for RGB). */
static void assert_pattern(const anet_png_image *img, int width, int height, int channels)
{
    assert_int_equal(img->width, width);
    assert_int_equal(img->height, height);
    assert_non_null(img->rgba);
    for (int y = 0; y < height; y++)
        for (int x = 0; x < width; x++)
            for (int c = 0; c < 4; c++) {
                int want = c < channels ? pattern(x, y, c) : 255;
                int got = img->rgba[((size_t)y * width + x) * 4 + c];
                if (got != want)
                    fail_msg("pixel (%d, %d) channel %d: %d, want %d", x, y, c, got, want);
            }
}

/* The value of key in img, NULL if absent. */
static const char *text_value(const anet_png_image *img, const char *key)
{
    for (int i = 0; i < img->n_text; i++)
        if (strcmp(img->text[i].key, key) == 0)
            return img->text[i].value;
    return NULL;
}

static const anet_png_text sample_text[] = {
    {"Software", "anet 0.1.0"},
    {"Title", "a network\nwith two lines"},
    {"anet.scene", "network.rows = 12; caf\xe9"}, /* Latin-1 value */
    {"Empty", ""},
};
#define N_SAMPLE_TEXT ((int)(sizeof sample_text / sizeof sample_text[0]))

static void assert_sample_text(const anet_png_image *img)
{
    assert_int_equal(img->n_text, N_SAMPLE_TEXT);
    for (int i = 0; i < N_SAMPLE_TEXT; i++) {
        assert_string_equal(img->text[i].key, sample_text[i].key);
        assert_string_equal(img->text[i].value, sample_text[i].value);
    }
}

static void round_trip(const char *name, int width, int height, int channels, int stride)
{
    const char *path = tmp_path(name);
    unsigned char *px = make_pixels(width, height, channels, stride);
    anet_error err;
    anet_error_reset(&err);
    assert_int_equal(
        anet_png_write(path, px, width, height, stride, channels, sample_text, N_SAMPLE_TEXT, &err),
        ANET_OK);
    assert_int_equal(err.status, ANET_OK);
    scratch_assert_no_temporaries(tmpdir);

    anet_png_image img;
    assert_int_equal(anet_png_read(path, &img, &err), ANET_OK);
    assert_pattern(&img, width, height, channels);
    assert_sample_text(&img);
    anet_png_image_free(&img);
    assert_null(img.rgba);
    assert_int_equal(img.n_text, 0);
    free(px);
}

static void test_round_trip_rgb(void **state)
{
    (void)state;
    round_trip("rgb.png", 7, 5, 3, 7 * 3);
}

static void test_round_trip_rgba(void **state)
{
    (void)state;
    round_trip("rgba.png", 7, 5, 4, 7 * 4);
}

static void test_round_trip_sizes(void **state)
{
    (void)state;
    round_trip("1x1.png", 1, 1, 3, 3);
    round_trip("1x9.png", 1, 9, 4, 4);
    round_trip("9x1.png", 9, 1, 3, 27);
    round_trip("big.png", 301, 203, 4, 301 * 4);
}

static void test_stride(void **state)
{
    (void)state;
    round_trip("stride_rgb.png", 7, 5, 3, 7 * 3 + 5);
    round_trip("stride_rgba.png", 7, 5, 4, 7 * 4 + 13);
}

static void test_no_text(void **state)
{
    (void)state;
    const char *path = tmp_path("notext.png");
    unsigned char *px = make_pixels(7, 5, 3, 21);
    anet_error err;
    anet_error_reset(&err);
    assert_int_equal(anet_png_write(path, px, 7, 5, 21, 3, NULL, 0, &err), ANET_OK);
    anet_png_image img;
    assert_int_equal(anet_png_read(path, &img, &err), ANET_OK);
    assert_pattern(&img, 7, 5, 3);
    assert_int_equal(img.n_text, 0);
    assert_null(img.text);
    anet_png_image_free(&img);
    free(px);
}

static void test_overwrite(void **state)
{
    (void)state;
    const char *path = tmp_path("over.png");
    unsigned char *px = make_pixels(7, 5, 4, 28);
    anet_error err;
    anet_error_reset(&err);
    write_bytes(path, "old contents", 12);
    assert_int_equal(anet_png_write(path, px, 7, 5, 28, 4, NULL, 0, &err), ANET_OK);
    anet_png_image img;
    assert_int_equal(anet_png_read(path, &img, &err), ANET_OK);
    assert_pattern(&img, 7, 5, 4);
    anet_png_image_free(&img);
    scratch_assert_no_temporaries(tmpdir);
    free(px);
}

/* A write that must fail with status, leaving neither path nor a temporary. */
static void expect_write_error(const char *path, const unsigned char *px, int w, int h, int stride,
                               int channels, const anet_png_text *text, int n_text, int status,
                               const char *needle)
{
    anet_error err;
    anet_error_reset(&err);
    assert_int_equal(anet_png_write(path, px, w, h, stride, channels, text, n_text, &err), status);
    assert_int_equal(err.status, status);
    if (needle != NULL && strstr(err.text, needle) == NULL)
        fail_msg("error '%s' does not mention '%s'", err.text, needle);
    assert_null(strchr(err.text, '\n'));
    assert_false(file_exists(path));
    scratch_assert_no_temporaries(tmpdir);
}

static void test_write_bad_arguments(void **state)
{
    (void)state;
    const char *path = tmp_path("bad.png");
    unsigned char *px = make_pixels(7, 5, 4, 28);
    expect_write_error(path, NULL, 7, 5, 28, 4, NULL, 0, ANET_EINPUT, path);
    expect_write_error(path, px, 0, 5, 28, 4, NULL, 0, ANET_EINPUT, "size");
    expect_write_error(path, px, 7, 0, 28, 4, NULL, 0, ANET_EINPUT, "size");
    expect_write_error(path, px, -7, 5, 28, 4, NULL, 0, ANET_EINPUT, "size");
    expect_write_error(path, px, 7, 5, 28, 2, NULL, 0, ANET_EINPUT, "channels");
    expect_write_error(path, px, 7, 5, 28, 1, NULL, 0, ANET_EINPUT, "channels");
    expect_write_error(path, px, 7, 5, 27, 4, NULL, 0, ANET_EINPUT, "stride");
    expect_write_error(path, px, 7, 5, 20, 3, NULL, 0, ANET_EINPUT, "stride");
    expect_write_error(path, px, 7, 5, 28, 4, NULL, 2, ANET_EINPUT, "text");
    expect_write_error(path, px, 7, 5, 28, 4, sample_text, -1, ANET_EINPUT, "text");

    char long_key[81];
    memset(long_key, 'k', 80);
    long_key[80] = '\0';
    const anet_png_text bad[] = {
        {"", "v"},         {long_key, "v"},  {" lead", "v"}, {"trail ", "v"}, {"a  b", "v"},
        {"tab\tkey", "v"}, {"nl\nkey", "v"}, {NULL, "v"},    {"fine", NULL},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        anet_png_text list[2] = {{"Software", "anet"}, bad[i]};
        expect_write_error(path, px, 7, 5, 28, 4, list, 2, ANET_EINPUT, "text key");
    }

    /* the limits themselves are fine */
    long_key[79] = '\0';
    const anet_png_text good[] = {{long_key, "v"}, {"k", "v"}, {"a b", "v"}, {"\xe9t\xe9", "v"}};
    anet_error err;
    anet_error_reset(&err);
    assert_int_equal(anet_png_write(path, px, 7, 5, 28, 4, good, 4, &err), ANET_OK);
    anet_png_image img;
    assert_int_equal(anet_png_read(path, &img, &err), ANET_OK);
    assert_int_equal(img.n_text, 4);
    for (int i = 0; i < 4; i++)
        assert_string_equal(img.text[i].key, good[i].key);
    anet_png_image_free(&img);
    free(px);
}

static void test_write_missing_directory(void **state)
{
    (void)state;
    const char *path = tmp_path("no/such/dir/x.png");
    unsigned char *px = make_pixels(7, 5, 3, 21);
    expect_write_error(path, px, 7, 5, 21, 3, sample_text, N_SAMPLE_TEXT, ANET_EIO, path);
    assert_false(file_exists(tmp_path("no")));
    free(px);
}

/* The temporary is created and written but cannot be renamed onto a
 * directory: the commit removes it. */
static void test_write_onto_directory(void **state)
{
    (void)state;
    const char *path = tmp_path("adir.png");
    assert_int_equal(mkdir(path, 0777), 0);
    unsigned char *px = make_pixels(7, 5, 3, 21);
    anet_error err;
    anet_error_reset(&err);
    assert_int_equal(anet_png_write(path, px, 7, 5, 21, 3, NULL, 0, &err), ANET_EIO);
    assert_non_null(strstr(err.text, path));
    scratch_assert_no_temporaries(tmpdir);
    struct stat st;
    assert_int_equal(stat(path, &st), 0);
    assert_true(S_ISDIR(st.st_mode));
    assert_int_equal(rmdir(path), 0);
    free(px);
}

/* A write that fails half way (file size limit): ANET_EIO, no file, no
 * temporary. */
static void test_write_fails_midway(void **state)
{
    (void)state;
    const char *path = tmp_path("limited.png");
    int w = 256, h = 256;
    unsigned char *px = malloc((size_t)w * h * 3);
    assert_non_null(px);
    uint32_t s = 12345;
    for (size_t i = 0; i < (size_t)w * h * 3; i++) {
        s = s * 1664525u + 1013904223u;
        px[i] = (unsigned char)(s >> 24); /* noise: does not compress */
    }
    struct rlimit old, lim;
    assert_int_equal(getrlimit(RLIMIT_FSIZE, &old), 0);
    lim = old;
    lim.rlim_cur = 16384;
    void (*old_handler)(int) = signal(SIGXFSZ, SIG_IGN);
    assert_int_equal(setrlimit(RLIMIT_FSIZE, &lim), 0);
    anet_error err;
    anet_error_reset(&err);
    int rc = anet_png_write(path, px, w, h, w * 3, 3, sample_text, N_SAMPLE_TEXT, &err);
    setrlimit(RLIMIT_FSIZE, &old);
    signal(SIGXFSZ, old_handler);
    assert_int_equal(rc, ANET_EIO);
    assert_non_null(strstr(err.text, path));
    assert_false(file_exists(path));
    scratch_assert_no_temporaries(tmpdir);
    free(px);
}

/* A read that must fail with status and a one-line message naming the path
 * and containing needle, leaving img empty. */
static void expect_read_error(const char *path, int status, const char *needle)
{
    anet_png_image img;
    memset(&img, 0x5A, sizeof img);
    anet_error err;
    anet_error_reset(&err);
    assert_int_equal(anet_png_read(path, &img, &err), status);
    assert_int_equal(err.status, status);
    if (strstr(err.text, path) == NULL)
        fail_msg("error '%s' does not name %s", err.text, path);
    if (needle != NULL && strstr(err.text, needle) == NULL)
        fail_msg("error '%s' does not mention '%s'", err.text, needle);
    assert_null(strchr(err.text, '\n'));
    assert_null(img.rgba);
    assert_null(img.text);
    assert_int_equal(img.n_text, 0);
    assert_int_equal(img.width, 0);
    assert_int_equal(img.height, 0);
    anet_png_image_free(&img);
}

static void test_read_missing(void **state)
{
    (void)state;
    expect_read_error(tmp_path("missing.png"), ANET_EIO, "cannot open");
    expect_read_error(tmpdir, ANET_EIO, NULL); /* a directory */
}

static void test_read_not_png(void **state)
{
    (void)state;
    const char *path = tmp_path("text.png");
    const char *text = "network.rows = 12;\nnetwork.cols = 12;\n";
    write_bytes(path, text, strlen(text));
    expect_read_error(path, ANET_EINPUT, "not a PNG");
    write_bytes(path, "", 0);
    expect_read_error(path, ANET_EINPUT, "not a PNG");
    write_bytes(path, "GIF8", 4);
    expect_read_error(path, ANET_EINPUT, "not a PNG");
    /* the signature with a flipped byte (e.g. a text-mode transfer) */
    write_bytes(path, "\x89PNG\n\n\x1a\n\0\0\0\rIHDR", 16);
    expect_read_error(path, ANET_EINPUT, "not a PNG");
}

/* A valid PNG of a few IDAT chunks' worth, its bytes in *n. */
static unsigned char *sample_png(const char *path, size_t *n)
{
    int w = 40, h = 30;
    unsigned char *px = make_pixels(w, h, 3, w * 3);
    anet_error err;
    anet_error_reset(&err);
    assert_int_equal(anet_png_write(path, px, w, h, w * 3, 3, sample_text, N_SAMPLE_TEXT, &err),
                     ANET_OK);
    free(px);
    return read_bytes(path, n);
}

static void test_read_truncated(void **state)
{
    (void)state;
    size_t n;
    unsigned char *png = sample_png(tmp_path("whole.png"), &n);
    assert_true(n > 100);
    const char *path = tmp_path("truncated.png");
    size_t lengths[] = {1,  4,     7,      8,      12,     20,     33,   40,
                        60, n / 2, n - 30, n - 13, n - 12, n - 10, n - 1};
    for (size_t i = 0; i < sizeof lengths / sizeof lengths[0]; i++) {
        write_bytes(path, png, lengths[i]);
        expect_read_error(path, ANET_EINPUT, "truncated or corrupt PNG");
    }
    /* and the whole file reads */
    write_bytes(path, png, n);
    anet_png_image img;
    anet_error err;
    anet_error_reset(&err);
    assert_int_equal(anet_png_read(path, &img, &err), ANET_OK);
    assert_pattern(&img, 40, 30, 3);
    anet_png_image_free(&img);
    free(png);
}

static uint32_t crc32_of(const unsigned char *p, size_t n)
{
    uint32_t c = 0xffffffffu;
    for (size_t i = 0; i < n; i++) {
        c ^= p[i];
        for (int k = 0; k < 8; k++)
            c = (c >> 1) ^ (0xedb88320u & (0u - (c & 1u)));
    }
    return c ^ 0xffffffffu;
}

static uint32_t be32(const unsigned char *p)
{
    return (uint32_t)p[0] << 24 | (uint32_t)p[1] << 16 | (uint32_t)p[2] << 8 | p[3];
}

static void put_be32(unsigned char *p, uint32_t v)
{
    p[0] = (unsigned char)(v >> 24);
    p[1] = (unsigned char)(v >> 16);
    p[2] = (unsigned char)(v >> 8);
    p[3] = (unsigned char)v;
}

/* Offset of the first chunk of the given type (its length field); its data
 * length in *len. */
static size_t find_chunk(const unsigned char *png, size_t n, const char *type, uint32_t *len)
{
    size_t off = 8;
    *len = 0;
    while (off + 12 <= n) {
        uint32_t l = be32(png + off);
        if (memcmp(png + off + 4, type, 4) == 0) {
            *len = l;
            return off;
        }
        off += 12 + (size_t)l;
    }
    fail_msg("no %s chunk", type);
    return 0;
}

static void fix_crc(unsigned char *png, size_t off, uint32_t len)
{
    put_be32(png + off + 8 + len, crc32_of(png + off + 4, 4 + (size_t)len));
}

static void test_read_corrupt(void **state)
{
    (void)state;
    size_t n;
    unsigned char *png = sample_png(tmp_path("whole2.png"), &n);
    unsigned char *bad = malloc(n);
    assert_non_null(bad);
    const char *path = tmp_path("corrupt.png");
    uint32_t len;
    size_t idat = find_chunk(png, n, "IDAT", &len);
    assert_true(len > 20);

    /* a flipped IDAT byte with the CRC left alone: zlib notices, or else
     * libpng's CRC check at the end of the chunk */
    size_t where[] = {0, 1, 2, 10, len / 2, len - 5, len - 1};
    for (size_t i = 0; i < sizeof where / sizeof where[0]; i++) {
        memcpy(bad, png, n);
        bad[idat + 8 + where[i]] ^= 0x5A;
        write_bytes(path, bad, n);
        expect_read_error(path, ANET_EINPUT, "truncated or corrupt PNG");
    }
    /* intact data, damaged CRC */
    for (int k = 0; k < 4; k++) {
        memcpy(bad, png, n);
        bad[idat + 8 + len + k] ^= 0x10;
        write_bytes(path, bad, n);
        expect_read_error(path, ANET_EINPUT, "CRC");
    }

    /* the same with a matching CRC: zlib may or may not notice; no crash,
     * and either an error or an image of the right size */
    for (size_t i = 0; i < sizeof where / sizeof where[0]; i++) {
        for (int bit = 0; bit < 8; bit++) {
            memcpy(bad, png, n);
            bad[idat + 8 + where[i]] ^= (unsigned char)(1u << bit);
            fix_crc(bad, idat, len);
            write_bytes(path, bad, n);
            anet_png_image img;
            anet_error err;
            anet_error_reset(&err);
            int rc = anet_png_read(path, &img, &err);
            if (rc == ANET_OK) {
                assert_int_equal(img.width, 40);
                assert_int_equal(img.height, 30);
                assert_non_null(img.rgba);
            } else {
                assert_int_equal(rc, ANET_EINPUT);
                assert_non_null(strstr(err.text, "truncated or corrupt PNG"));
                assert_null(img.rgba);
            }
            anet_png_image_free(&img);
        }
    }

    /* IHDR: a bad CRC, a zero width, an impossible bit depth */
    uint32_t ihdr_len;
    size_t ihdr = find_chunk(png, n, "IHDR", &ihdr_len);
    memcpy(bad, png, n);
    bad[ihdr + 8] ^= 1;
    write_bytes(path, bad, n);
    expect_read_error(path, ANET_EINPUT, "truncated or corrupt PNG");
    memcpy(bad, png, n);
    put_be32(bad + ihdr + 8, 0);
    fix_crc(bad, ihdr, ihdr_len);
    write_bytes(path, bad, n);
    expect_read_error(path, ANET_EINPUT, "truncated or corrupt PNG");
    memcpy(bad, png, n);
    bad[ihdr + 8 + 8] = 7;
    fix_crc(bad, ihdr, ihdr_len);
    write_bytes(path, bad, n);
    expect_read_error(path, ANET_EINPUT, "truncated or corrupt PNG");

    /* an image claiming more rows than its data holds */
    memcpy(bad, png, n);
    put_be32(bad + ihdr + 12, 3000);
    fix_crc(bad, ihdr, ihdr_len);
    write_bytes(path, bad, n);
    expect_read_error(path, ANET_EINPUT, "truncated or corrupt PNG");

    /* a huge header (libpng's limits or ours) */
    memcpy(bad, png, n);
    put_be32(bad + ihdr + 8, 900000);
    put_be32(bad + ihdr + 12, 900000);
    fix_crc(bad, ihdr, ihdr_len);
    write_bytes(path, bad, n);
    expect_read_error(path, ANET_EINPUT, NULL);
    /* just over our cap (16384 x 16384 took 3.2 GB and 33 s to compare), and
     * a header within libpng's limits: refused at the header, naming the cap */
    memcpy(bad, png, n);
    put_be32(bad + ihdr + 8, 16384);
    put_be32(bad + ihdr + 12, 16384);
    fix_crc(bad, ihdr, ihdr_len);
    write_bytes(path, bad, n);
    expect_read_error(path, ANET_EINPUT,
                      "image too large (16384 x 16384 pixels): at most 67108864");
    memcpy(bad, png, n);
    put_be32(bad + ihdr + 8, 8193);
    put_be32(bad + ihdr + 12, 8192);
    fix_crc(bad, ihdr, ihdr_len);
    write_bytes(path, bad, n);
    expect_read_error(path, ANET_EINPUT, "image too large (8193 x 8192 pixels)");

    /* garbage after the signature */
    memcpy(bad, png, n);
    for (size_t i = 8; i < n; i++)
        bad[i] = (unsigned char)(i * 131 + 7);
    write_bytes(path, bad, n);
    expect_read_error(path, ANET_EINPUT, "truncated or corrupt PNG");

    /* IDAT removed altogether: the chunk type renamed to a private one */
    memcpy(bad, png, n);
    memcpy(bad + idat + 4, "xDAT", 4);
    fix_crc(bad, idat, len);
    write_bytes(path, bad, n);
    expect_read_error(path, ANET_EINPUT, "truncated or corrupt PNG");

    free(bad);
    free(png);
}

/* stderr redirected to a file while libpng warns: library code never
 * prints. */
static int saved_stderr = -1;

static void capture_stderr(const char *path)
{
    fflush(stderr);
    saved_stderr = dup(2);
    assert_true(saved_stderr >= 0);
    int fd = open(path, O_WRONLY | O_CREAT | O_TRUNC, 0666);
    assert_true(fd >= 0);
    assert_true(dup2(fd, 2) == 2);
    close(fd);
}

static void restore_stderr(void)
{
    fflush(stderr);
    dup2(saved_stderr, 2);
    close(saved_stderr);
    saved_stderr = -1;
}

static void test_warnings_are_silent(void **state)
{
    (void)state;
    size_t n;
    unsigned char *png = sample_png(tmp_path("whole3.png"), &n);
    uint32_t len;
    size_t text = find_chunk(png, n, "tEXt", &len);
    png[text + 8 + len - 1] ^= 0x20; /* an ancillary chunk's CRC no longer matches */
    const char *path = tmp_path("bad_text_crc.png");
    write_bytes(path, png, n);
    const char *log = tmp_path("stderr.txt");

    anet_png_image img;
    anet_error err;
    anet_error_reset(&err);
    capture_stderr(log);
    int rc = anet_png_read(path, &img, &err);
    /* and errors, which must not print either */
    anet_png_image bad;
    anet_error err2;
    anet_error_reset(&err2);
    write_bytes(tmp_path("short.png"), png, n / 2);
    int rc2 = anet_png_read(tmp_path("short.png"), &bad, &err2);
    restore_stderr();

    /* libpng drops the damaged chunk with a warning and reads the rest */
    assert_int_equal(rc, ANET_OK);
    assert_pattern(&img, 40, 30, 3);
    assert_int_equal(img.n_text, N_SAMPLE_TEXT - 1);
    assert_null(text_value(&img, sample_text[0].key));
    anet_png_image_free(&img);
    assert_int_equal(rc2, ANET_EINPUT);
    size_t logged;
    FILE *f = fopen(log, "rb");
    assert_non_null(f);
    fseek(f, 0, SEEK_END);
    logged = (size_t)ftell(f);
    fclose(f);
    assert_int_equal(logged, 0);
    free(png);
}

/* ------------------------------------------ other colour types and depths */

typedef struct {
    int width, height, color, depth, interlace;
    const png_color *palette;
    int n_palette;
    const png_byte *trans; /* palette alpha */
    int n_trans;
    const png_color_16 *trans_color; /* gray or RGB tRNS */
    png_text *text;                  /* written before the image */
    int n_text;
    png_text *text_end; /* written after it */
    int n_text_end;
} raw_spec;

static void raw_error(png_structp png, png_const_charp msg)
{
    (void)png;
    fail_msg("libpng (test writer): %s", msg);
}

static void raw_warning(png_structp png, png_const_charp msg)
{
    (void)png;
    fail_msg("libpng warning (test writer): %s", msg);
}

static int channels_of(int color)
{
    switch (color) {
    case PNG_COLOR_TYPE_GRAY:
    case PNG_COLOR_TYPE_PALETTE:
        return 1;
    case PNG_COLOR_TYPE_GRAY_ALPHA:
        return 2;
    case PNG_COLOR_TYPE_RGB:
        return 3;
    default:
        return 4;
    }
}

/* Writes a PNG with libpng directly: samples[(y * width + x) * channels + c]
 * are the values (0 .. 2^depth - 1), packed here as PNG requires. */
static void write_raw(const char *path, const raw_spec *s, const unsigned *samples)
{
    int ch = channels_of(s->color);
    size_t rowbytes = ((size_t)s->width * ch * s->depth + 7) / 8;
    unsigned char *data = calloc((size_t)s->height, rowbytes);
    png_bytep *rows = malloc((size_t)s->height * sizeof *rows);
    assert_non_null(data);
    assert_non_null(rows);
    for (int y = 0; y < s->height; y++) {
        rows[y] = data + (size_t)y * rowbytes;
        for (int i = 0; i < s->width * ch; i++) {
            unsigned v = samples[(size_t)y * s->width * ch + i];
            assert_true(v < (1u << s->depth));
            if (s->depth == 16) {
                rows[y][2 * i] = (unsigned char)(v >> 8);
                rows[y][2 * i + 1] = (unsigned char)v;
            } else if (s->depth == 8) {
                rows[y][i] = (unsigned char)v;
            } else {
                int per_byte = 8 / s->depth;
                int shift = 8 - s->depth * (i % per_byte + 1);
                rows[y][i / per_byte] |= (unsigned char)(v << shift);
            }
        }
    }
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, NULL, raw_error, raw_warning);
    assert_non_null(png);
    png_infop info = png_create_info_struct(png);
    assert_non_null(info);
    png_init_io(png, f);
    png_set_IHDR(png, info, (png_uint_32)s->width, (png_uint_32)s->height, s->depth, s->color,
                 s->interlace, PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
    if (s->palette != NULL)
        png_set_PLTE(png, info, s->palette, s->n_palette);
    if (s->trans != NULL || s->trans_color != NULL)
        png_set_tRNS(png, info, s->trans, s->n_trans, s->trans_color);
    if (s->n_text > 0)
        png_set_text(png, info, s->text, s->n_text);
    png_write_info(png, info);
    if (s->interlace != PNG_INTERLACE_NONE)
        png_set_interlace_handling(png);
    png_write_image(png, rows);
    if (s->n_text_end > 0)
        png_set_text(png, info, s->text_end, s->n_text_end);
    png_write_end(png, info);
    png_destroy_write_struct(&png, &info);
    assert_int_equal(fclose(f), 0);
    free(rows);
    free(data);
}

/* Reads path and compares with want (width * height RGBA quadruples). */
static void assert_rgba(const char *path, int width, int height, const unsigned char *want)
{
    anet_png_image img;
    anet_error err;
    anet_error_reset(&err);
    if (anet_png_read(path, &img, &err) != ANET_OK)
        fail_msg("%s", err.text);
    assert_int_equal(img.width, width);
    assert_int_equal(img.height, height);
    for (int y = 0; y < height; y++)
        for (int x = 0; x < width; x++)
            for (int c = 0; c < 4; c++) {
                size_t i = ((size_t)y * width + x) * 4 + c;
                if (img.rgba[i] != want[i])
                    fail_msg("%s: pixel (%d, %d) channel %d: %d, want %d", path, x, y, c,
                             img.rgba[i], want[i]);
            }
    anet_png_image_free(&img);
}

/* A sample pattern of the given bit depth. */
static unsigned sample(int x, int y, int c, int depth)
{
    unsigned max = (1u << depth) - 1;
    if (depth == 16)
        return (unsigned)(x * 4099 + y * 3343 + c * 21841 + x * y * 77) & max;
    return (unsigned)(x * 3 + y * 5 + c * 7 + x * y) % (max + 1);
}

/* The 8-bit value libpng gives a sample: low depths scaled up exactly
 * (1 -> 255, 3 of 2 bits -> 255, 15 of 4 bits -> 255), 16 bits cut to their
 * high byte (png_set_strip_16). */
static unsigned char to8(unsigned v, int depth)
{
    if (depth == 16)
        return (unsigned char)(v >> 8);
    return (unsigned char)(v * 255 / ((1u << depth) - 1));
}

/* Gray, gray + alpha, RGB and RGBA at every depth PNG allows, optionally with
 * a tRNS colour and interlaced. */
static void check_direct(const char *name, int color, int depth, int interlace, int use_trns)
{
    int w = 13, h = 11, ch = channels_of(color);
    unsigned *samples = malloc((size_t)w * h * ch * sizeof *samples);
    unsigned char *want = malloc((size_t)w * h * 4);
    assert_non_null(samples);
    assert_non_null(want);
    png_color_16 tc;
    memset(&tc, 0, sizeof tc);
    tc.gray = (png_uint_16)sample(2, 1, 0, depth);
    tc.red = (png_uint_16)sample(2, 1, 0, depth);
    tc.green = (png_uint_16)sample(2, 1, 1, depth);
    tc.blue = (png_uint_16)sample(2, 1, 2, depth);
    int n_transparent = 0;
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            unsigned *s = samples + ((size_t)y * w + x) * ch;
            unsigned char *o = want + ((size_t)y * w + x) * 4;
            for (int c = 0; c < ch; c++)
                s[c] = sample(x, y, c, depth);
            int gray = color == PNG_COLOR_TYPE_GRAY || color == PNG_COLOR_TYPE_GRAY_ALPHA;
            for (int c = 0; c < 3; c++)
                o[c] = to8(s[gray ? 0 : c], depth);
            o[3] = (color & PNG_COLOR_MASK_ALPHA) ? to8(s[ch - 1], depth) : 255;
            if (use_trns) {
                int match =
                    gray ? s[0] == tc.gray : s[0] == tc.red && s[1] == tc.green && s[2] == tc.blue;
                if (match) {
                    o[3] = 0;
                    n_transparent++;
                }
            }
        }
    if (use_trns)
        assert_true(n_transparent > 0);
    raw_spec spec = {w, h, color, depth, interlace, NULL, 0, NULL, 0, NULL, NULL, 0, NULL, 0};
    if (use_trns)
        spec.trans_color = &tc;
    const char *path = tmp_path(name);
    write_raw(path, &spec, samples);
    assert_rgba(path, w, h, want);
    free(want);
    free(samples);
}

static void test_gray(void **state)
{
    (void)state;
    check_direct("gray1.png", PNG_COLOR_TYPE_GRAY, 1, PNG_INTERLACE_NONE, 0);
    check_direct("gray2.png", PNG_COLOR_TYPE_GRAY, 2, PNG_INTERLACE_NONE, 0);
    check_direct("gray4.png", PNG_COLOR_TYPE_GRAY, 4, PNG_INTERLACE_NONE, 0);
    check_direct("gray8.png", PNG_COLOR_TYPE_GRAY, 8, PNG_INTERLACE_NONE, 0);
    check_direct("gray16.png", PNG_COLOR_TYPE_GRAY, 16, PNG_INTERLACE_NONE, 0);
    check_direct("gray1_trns.png", PNG_COLOR_TYPE_GRAY, 1, PNG_INTERLACE_NONE, 1);
    check_direct("gray4_trns.png", PNG_COLOR_TYPE_GRAY, 4, PNG_INTERLACE_NONE, 1);
    check_direct("gray8_trns.png", PNG_COLOR_TYPE_GRAY, 8, PNG_INTERLACE_NONE, 1);
    check_direct("gray16_trns.png", PNG_COLOR_TYPE_GRAY, 16, PNG_INTERLACE_NONE, 1);
    check_direct("gray2_adam7.png", PNG_COLOR_TYPE_GRAY, 2, PNG_INTERLACE_ADAM7, 0);
}

static void test_gray_alpha(void **state)
{
    (void)state;
    check_direct("ga8.png", PNG_COLOR_TYPE_GRAY_ALPHA, 8, PNG_INTERLACE_NONE, 0);
    check_direct("ga16.png", PNG_COLOR_TYPE_GRAY_ALPHA, 16, PNG_INTERLACE_NONE, 0);
}

static void test_rgb_depths(void **state)
{
    (void)state;
    check_direct("rgb8.png", PNG_COLOR_TYPE_RGB, 8, PNG_INTERLACE_NONE, 0);
    check_direct("rgb16.png", PNG_COLOR_TYPE_RGB, 16, PNG_INTERLACE_NONE, 0);
    check_direct("rgb8_trns.png", PNG_COLOR_TYPE_RGB, 8, PNG_INTERLACE_NONE, 1);
    check_direct("rgb16_trns.png", PNG_COLOR_TYPE_RGB, 16, PNG_INTERLACE_NONE, 1);
    check_direct("rgba8.png", PNG_COLOR_TYPE_RGBA, 8, PNG_INTERLACE_NONE, 0);
    check_direct("rgba16.png", PNG_COLOR_TYPE_RGBA, 16, PNG_INTERLACE_NONE, 0);
}

static void test_interlaced(void **state)
{
    (void)state;
    check_direct("rgb8_adam7.png", PNG_COLOR_TYPE_RGB, 8, PNG_INTERLACE_ADAM7, 0);
    check_direct("rgba16_adam7.png", PNG_COLOR_TYPE_RGBA, 16, PNG_INTERLACE_ADAM7, 0);
    check_direct("ga8_adam7.png", PNG_COLOR_TYPE_GRAY_ALPHA, 8, PNG_INTERLACE_ADAM7, 0);
}

/* Palette images of 1, 2, 4 and 8 bits, with no, a partial or a full tRNS. */
static void check_palette(const char *name, int depth, int n_trans, int interlace)
{
    int w = 13, h = 11;
    int n_pal = 1 << depth;
    if (n_pal > 200)
        n_pal = 200; /* palettes need not be full */
    png_color pal[256];
    png_byte trans[256];
    for (int i = 0; i < n_pal; i++) {
        pal[i].red = (png_byte)(i * 47 + 3);
        pal[i].green = (png_byte)(255 - i * 29);
        pal[i].blue = (png_byte)(i * i + 11);
        trans[i] = (png_byte)(i * 61 + 5);
    }
    assert_true(n_trans <= n_pal);
    unsigned *samples = malloc((size_t)w * h * sizeof *samples);
    unsigned char *want = malloc((size_t)w * h * 4);
    assert_non_null(samples);
    assert_non_null(want);
    for (int y = 0; y < h; y++)
        for (int x = 0; x < w; x++) {
            unsigned idx = (unsigned)(x * 3 + y * 7 + x * y) % (unsigned)n_pal;
            samples[(size_t)y * w + x] = idx;
            unsigned char *o = want + ((size_t)y * w + x) * 4;
            o[0] = pal[idx].red;
            o[1] = pal[idx].green;
            o[2] = pal[idx].blue;
            o[3] = (int)idx < n_trans ? trans[idx] : 255;
        }
    raw_spec spec = {w,
                     h,
                     PNG_COLOR_TYPE_PALETTE,
                     depth,
                     interlace,
                     pal,
                     n_pal,
                     n_trans > 0 ? trans : NULL,
                     n_trans,
                     NULL,
                     NULL,
                     0,
                     NULL,
                     0};
    const char *path = tmp_path(name);
    write_raw(path, &spec, samples);
    assert_rgba(path, w, h, want);
    free(want);
    free(samples);
}

static void test_palette(void **state)
{
    (void)state;
    check_palette("pal1.png", 1, 0, PNG_INTERLACE_NONE);
    check_palette("pal1_trns.png", 1, 1, PNG_INTERLACE_NONE);
    check_palette("pal2_trns.png", 2, 3, PNG_INTERLACE_NONE);
    check_palette("pal4.png", 4, 0, PNG_INTERLACE_NONE);
    check_palette("pal4_trns.png", 4, 16, PNG_INTERLACE_NONE);
    check_palette("pal8.png", 8, 0, PNG_INTERLACE_NONE);
    check_palette("pal8_trns.png", 8, 100, PNG_INTERLACE_NONE);
    check_palette("pal8_trns_adam7.png", 8, 100, PNG_INTERLACE_ADAM7);
}

/* tEXt, zTXt and iTXt chunks, before and after the image data. */
static void test_text_kinds(void **state)
{
    (void)state;
    png_text before[3], after[2];
    memset(before, 0, sizeof before);
    memset(after, 0, sizeof after);
    char k0[] = "Plain", v0[] = "a tEXt chunk";
    char k1[] = "Compressed", v1[] = "a zTXt chunk, zTXt chunk, zTXt chunk, zTXt chunk";
    char k2[] = "International", v2[] = "an iTXt chunk: caf\xc3\xa9", lang[] = "fr";
    char k3[] = "Late", v3[] = "after IDAT";
    char k4[] = "LateCompressed", v4[] = "";
    before[0] = (png_text){.compression = PNG_TEXT_COMPRESSION_NONE, .key = k0, .text = v0};
    before[1] = (png_text){.compression = PNG_TEXT_COMPRESSION_zTXt, .key = k1, .text = v1};
    before[2] =
        (png_text){.compression = PNG_ITXT_COMPRESSION_zTXt, .key = k2, .text = v2, .lang = lang};
    after[0] = (png_text){.compression = PNG_TEXT_COMPRESSION_NONE, .key = k3, .text = v3};
    after[1] = (png_text){.compression = PNG_TEXT_COMPRESSION_zTXt, .key = k4, .text = v4};
    for (int i = 0; i < 3; i++)
        before[i].text_length = strlen(before[i].text);
    for (int i = 0; i < 2; i++)
        after[i].text_length = strlen(after[i].text);

    int w = 5, h = 3;
    unsigned samples[5 * 3 * 3];
    unsigned char want[5 * 3 * 4];
    for (int i = 0; i < w * h; i++) {
        for (int c = 0; c < 3; c++)
            want[4 * i + c] =
                (unsigned char)(samples[3 * i + c] = (unsigned)(i * 17 + c * 80) & 0xff);
        want[4 * i + 3] = 255;
    }
    raw_spec spec = {
        w,     h, PNG_COLOR_TYPE_RGB, 8, PNG_INTERLACE_NONE, NULL, 0, NULL, 0, NULL, before, 3,
        after, 2};
    const char *path = tmp_path("text_kinds.png");
    write_raw(path, &spec, samples);
    assert_rgba(path, w, h, want);

    size_t n;
    unsigned char *bytes = read_bytes(path, &n);
    uint32_t len;
    find_chunk(bytes, n, "tEXt", &len);
    find_chunk(bytes, n, "zTXt", &len);
    find_chunk(bytes, n, "iTXt", &len);
    free(bytes);

    anet_png_image img;
    anet_error err;
    anet_error_reset(&err);
    assert_int_equal(anet_png_read(path, &img, &err), ANET_OK);
    assert_int_equal(img.n_text, 5);
    assert_string_equal(text_value(&img, "Plain"), v0);
    assert_string_equal(text_value(&img, "Compressed"), v1);
    assert_string_equal(text_value(&img, "International"), v2);
    assert_string_equal(text_value(&img, "Late"), v3);
    assert_string_equal(text_value(&img, "LateCompressed"), v4);
    anet_png_image_free(&img);
}

/* The reader matches libpng's own simplified API on every file above. */
static void test_matches_simplified_api(void **state)
{
    (void)state;
    /* 8-bit and lower only: the simplified API treats 16-bit data as linear
     * light and converts it to sRGB */
    const char *names[] = {"gray1.png",      "gray2.png",     "gray4_trns.png", "gray8_trns.png",
                           "ga8.png",        "rgb8_trns.png", "rgb8_adam7.png", "pal1.png",
                           "pal2_trns.png",  "pal8_trns.png", "rgba.png",       "stride_rgb.png",
                           "gray2_adam7.png"};
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        const char *path = tmp_path(names[i]);
        if (!file_exists(path))
            continue; /* a test run on its own */
        png_image ref;
        memset(&ref, 0, sizeof ref);
        ref.version = PNG_IMAGE_VERSION;
        assert_true(png_image_begin_read_from_file(&ref, path));
        ref.format = PNG_FORMAT_RGBA;
        unsigned char *buf = malloc(PNG_IMAGE_SIZE(ref));
        assert_non_null(buf);
        assert_true(png_image_finish_read(&ref, NULL, buf, 0, NULL));
        anet_png_image img;
        anet_error err;
        anet_error_reset(&err);
        assert_int_equal(anet_png_read(path, &img, &err), ANET_OK);
        assert_int_equal(img.width, (int)ref.width);
        assert_int_equal(img.height, (int)ref.height);
        for (size_t j = 0; j < PNG_IMAGE_SIZE(ref); j++)
            if (img.rgba[j] != buf[j])
                fail_msg("%s: byte %zu: %d, libpng's simplified API gives %d", path, j, img.rgba[j],
                         buf[j]);
        anet_png_image_free(&img);
        free(buf);
    }
}

static void test_free_empty(void **state)
{
    (void)state;
    anet_png_image img;
    memset(&img, 0, sizeof img);
    anet_png_image_free(&img);
    anet_png_image_free(&img);
    anet_png_image_free(NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_round_trip_rgb),
        cmocka_unit_test(test_round_trip_rgba),
        cmocka_unit_test(test_round_trip_sizes),
        cmocka_unit_test(test_stride),
        cmocka_unit_test(test_no_text),
        cmocka_unit_test(test_overwrite),
        cmocka_unit_test(test_write_bad_arguments),
        cmocka_unit_test(test_write_missing_directory),
        cmocka_unit_test(test_write_onto_directory),
        cmocka_unit_test(test_write_fails_midway),
        cmocka_unit_test(test_read_missing),
        cmocka_unit_test(test_read_not_png),
        cmocka_unit_test(test_read_truncated),
        cmocka_unit_test(test_read_corrupt),
        cmocka_unit_test(test_warnings_are_silent),
        cmocka_unit_test(test_gray),
        cmocka_unit_test(test_gray_alpha),
        cmocka_unit_test(test_rgb_depths),
        cmocka_unit_test(test_interlaced),
        cmocka_unit_test(test_palette),
        cmocka_unit_test(test_text_kinds),
        cmocka_unit_test(test_matches_simplified_api),
        cmocka_unit_test(test_free_empty),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
