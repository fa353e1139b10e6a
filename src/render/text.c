#include "render/text.h"

#include <errno.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <ft2build.h>
#include FT_FREETYPE_H

struct anet_text {
    FT_Library lib;
    FT_Face face;
    char *path;
    int pixel_size;
    int ascent, descent; /* the font's line at this size, pixels */
};

/* FreeType's name for an error code, or its number when the library was
 * built without error strings. The buffer is used only for the number. */
static const char *ft_error_text(FT_Error e, char *buf, size_t size)
{
    const char *s = FT_Error_String(e);
    if (s != NULL)
        return s;
    snprintf(buf, size, "FreeType error 0x%02x", (unsigned)e);
    return buf;
}

static char *copy_string(const char *s)
{
    size_t n = strlen(s) + 1;
    char *c = malloc(n);
    if (c != NULL)
        memcpy(c, s, n);
    return c;
}

/* ANET_OK if path can be opened and read, else the ANET_EIO report. */
static int check_readable(const char *path, anet_error *err)
{
    errno = 0;
    FILE *f = fopen(path, "rb");
    if (f == NULL)
        return anet_error_set(err, ANET_EIO, "font '%s': cannot open: %s", path,
                              strerror(errno != 0 ? errno : ENOENT));
    unsigned char byte;
    errno = 0;
    size_t got = fread(&byte, 1, 1, f);
    int read_errno = errno;
    int failed = ferror(f);
    fclose(f);
    if (failed)
        return anet_error_set(err, ANET_EIO, "font '%s': cannot open: %s", path,
                              strerror(read_errno != 0 ? read_errno : EIO));
    if (got == 0)
        return anet_error_set(err, ANET_EIO, "font '%s': cannot open: the file is empty", path);
    return ANET_OK;
}

anet_text *anet_text_alloc(const char *font_path, int pixel_size, anet_error *err)
{
    const char *path = font_path != NULL ? font_path : "";
    if (path[0] == '\0') {
        /* the default font is a scene default (scene.h), not this layer's */
        anet_error_set(err, ANET_EINPUT, "no font file given");
        return NULL;
    }
    if (pixel_size < 1 || pixel_size > 1000) {
        anet_error_set(err, ANET_EINPUT, "font '%s': pixel size %d: must be in 1..1000", path,
                       pixel_size);
        return NULL;
    }
    if (check_readable(path, err) != ANET_OK)
        return NULL;

    anet_text *t = calloc(1, sizeof *t);
    if (t == NULL || (t->path = copy_string(path)) == NULL) {
        free(t);
        anet_error_set(err, ANET_ENOMEM, "font '%s': out of memory", path);
        return NULL;
    }
    t->pixel_size = pixel_size;

    char buf[64];
    FT_Error e = FT_Init_FreeType(&t->lib);
    if (e != 0) {
        t->lib = NULL;
        anet_error_set(err, e == FT_Err_Out_Of_Memory ? ANET_ENOMEM : ANET_EIO,
                       "font '%s': cannot start FreeType: %s", path,
                       ft_error_text(e, buf, sizeof buf));
        anet_text_free(t);
        return NULL;
    }
    e = FT_New_Face(t->lib, path, 0, &t->face);
    if (e != 0) {
        t->face = NULL;
        if (e == FT_Err_Unknown_File_Format)
            anet_error_set(err, ANET_EIO, "font '%s': not a font FreeType can read (%s)", path,
                           ft_error_text(e, buf, sizeof buf));
        else
            anet_error_set(err, e == FT_Err_Out_Of_Memory ? ANET_ENOMEM : ANET_EIO,
                           "font '%s': cannot load: %s", path, ft_error_text(e, buf, sizeof buf));
        anet_text_free(t);
        return NULL;
    }
    e = FT_Set_Pixel_Sizes(t->face, 0, (FT_UInt)pixel_size);
    if (e != 0) {
        anet_error_set(err, ANET_EIO, "font '%s': no %d-pixel size: %s", path, pixel_size,
                       ft_error_text(e, buf, sizeof buf));
        anet_text_free(t);
        return NULL;
    }
    const FT_Size_Metrics *m = &t->face->size->metrics;
    t->ascent = (int)((m->ascender + 63) >> 6);
    t->descent = (int)((-m->descender + 63) >> 6);
    if (t->ascent < 0)
        t->ascent = 0;
    if (t->descent < 0)
        t->descent = 0;
    return t;
}

void anet_text_free(anet_text *t)
{
    if (t == NULL)
        return;
    if (t->face != NULL)
        FT_Done_Face(t->face);
    if (t->lib != NULL)
        FT_Done_FreeType(t->lib);
    free(t->path);
    free(t);
}

const char *anet_text_font_path(const anet_text *t)
{
    return t->path;
}

int anet_text_pixel_size(const anet_text *t)
{
    return t->pixel_size;
}

void anet_text_line(const anet_text *t, int *ascent, int *descent)
{
    if (ascent != NULL)
        *ascent = t->ascent;
    if (descent != NULL)
        *descent = t->descent;
}

/* The next code point of a UTF-8 string, advancing *p; malformed sequences
 * (stray continuation bytes, overlong forms, surrogates, values past
 * U+10FFFF, truncation) give U+FFFD and skip one byte. */
static uint32_t utf8_next(const unsigned char **p)
{
    const unsigned char *s = *p;
    uint32_t c = s[0];
    if (c < 0x80) {
        *p = s + 1;
        return c;
    }
    int len;
    uint32_t min;
    if (c >= 0xC2 && c <= 0xDF) {
        len = 2;
        c &= 0x1F;
        min = 0x80;
    } else if (c >= 0xE0 && c <= 0xEF) {
        len = 3;
        c &= 0x0F;
        min = 0x800;
    } else if (c >= 0xF0 && c <= 0xF4) {
        len = 4;
        c &= 0x07;
        min = 0x10000;
    } else {
        *p = s + 1;
        return 0xFFFD;
    }
    for (int k = 1; k < len; k++) {
        if ((s[k] & 0xC0) != 0x80) { /* also stops at the terminating NUL */
            *p = s + 1;
            return 0xFFFD;
        }
        c = (c << 6) | (s[k] & 0x3F);
    }
    if (c < min || c > 0x10FFFF || (c >= 0xD800 && c <= 0xDFFF)) {
        *p = s + 1;
        return 0xFFFD;
    }
    *p = s + len;
    return c;
}

/* A 26.6 fixed-point position rounded to the nearest whole pixel. */
static long round26_6(FT_Pos v)
{
    return (long)((v + 32) >> 6);
}

/* Coverage (0-255) of pixel (col, row) of a rendered glyph bitmap. */
static int bitmap_coverage(const FT_Bitmap *b, int col, int row)
{
    int pitch = b->pitch;
    const unsigned char *line = pitch >= 0
                                    ? b->buffer + (size_t)row * (size_t)pitch
                                    : b->buffer + (size_t)(b->rows - 1 - row) * (size_t)-pitch;
    switch (b->pixel_mode) {
    case FT_PIXEL_MODE_GRAY:
        if (b->num_grays == 256 || b->num_grays == 0)
            return line[col];
        return (int)((unsigned)line[col] * 255u / (unsigned)(b->num_grays - 1));
    case FT_PIXEL_MODE_MONO:
        return (line[col >> 3] & (0x80 >> (col & 7))) ? 255 : 0;
    case FT_PIXEL_MODE_BGRA:
        return line[4 * col + 3];
    default:
        return 0; /* a mode a text font does not use: no ink */
    }
}

static int has_ink(const FT_Bitmap *b)
{
    if (b->width == 0 || b->rows == 0 || b->buffer == NULL)
        return 0;
    return b->pixel_mode == FT_PIXEL_MODE_GRAY || b->pixel_mode == FT_PIXEL_MODE_MONO ||
           b->pixel_mode == FT_PIXEL_MODE_BGRA;
}

typedef struct {
    unsigned char *rgba;
    int width, height, stride;
    long ox, oy; /* pen origin in image pixels */
    unsigned char rgb[3];
} blit_target;

/* Blends one pixel: colour over the image pixel with coverage a (1-255). */
static void blend(unsigned char *px, const unsigned char rgb[3], int a)
{
    int ad = px[3];
    if (ad == 255) {
        for (int c = 0; c < 3; c++)
            px[c] = (unsigned char)((rgb[c] * a + px[c] * (255 - a) + 127) / 255);
        return;
    }
    /* "over" with straight alpha: Ao = a + Ad (1 - a), Co = (C a + Cd Ad (1 - a)) / Ao */
    double fa = a / 255.0, fd = ad / 255.0;
    double fo = fa + fd * (1.0 - fa);
    for (int c = 0; c < 3; c++) {
        double v = (rgb[c] * fa + px[c] * fd * (1.0 - fa)) / fo;
        px[c] = (unsigned char)(v + 0.5);
    }
    px[3] = (unsigned char)(fo * 255.0 + 0.5);
}

static void blit_glyph(const blit_target *bt, const FT_Bitmap *b, long left, long top)
{
    for (int row = 0; row < (int)b->rows; row++) {
        long y = bt->oy + top + row;
        if (y < 0 || y >= bt->height)
            continue;
        unsigned char *line = bt->rgba + (size_t)y * (size_t)bt->stride;
        for (int col = 0; col < (int)b->width; col++) {
            long x = bt->ox + left + col;
            if (x < 0 || x >= bt->width)
                continue;
            int a = bitmap_coverage(b, col, row);
            if (a > 0)
                blend(line + 4 * (size_t)x, bt->rgb, a);
        }
    }
}

/* Lays s out from the pen origin: measures its box into ext and, if bt is
 * not NULL, draws each glyph. */
static int layout(anet_text *t, const char *s, anet_text_extent *ext, const blit_target *bt,
                  anet_error *err)
{
    FT_Face face = t->face;
    int kerning = FT_HAS_KERNING(face) ? 1 : 0;
    FT_Pos pen = 0; /* 26.6 */
    FT_UInt prev = 0;
    long x0 = 0, x1 = 0, ink_top = 0, ink_bottom = 0;
    int inked = 0;
    const unsigned char *p = (const unsigned char *)s;
    while (*p != '\0') {
        uint32_t cp = utf8_next(&p);
        FT_UInt gi = FT_Get_Char_Index(face, cp);
        if (kerning && prev != 0 && gi != 0) {
            FT_Vector delta;
            if (FT_Get_Kerning(face, prev, gi, FT_KERNING_DEFAULT, &delta) == 0)
                pen += delta.x;
        }
        FT_Error e = FT_Load_Glyph(face, gi, FT_LOAD_RENDER);
        if (e != 0) {
            char buf[64];
            return anet_error_set(err, ANET_EIO, "font '%s': glyph U+%04X: %s", t->path,
                                  (unsigned)cp, ft_error_text(e, buf, sizeof buf));
        }
        FT_GlyphSlot g = face->glyph;
        if (has_ink(&g->bitmap)) {
            long left = round26_6(pen) + g->bitmap_left;
            long top = -(long)g->bitmap_top; /* row of the bitmap's top, baseline = 0 */
            long right = left + (long)g->bitmap.width;
            long bottom = top + (long)g->bitmap.rows;
            if (left < x0)
                x0 = left;
            if (right > x1)
                x1 = right;
            if (!inked || top < ink_top)
                ink_top = top;
            if (!inked || bottom > ink_bottom)
                ink_bottom = bottom;
            inked = 1;
            if (bt != NULL)
                blit_glyph(bt, &g->bitmap, left, top);
        }
        pen += g->advance.x;
        prev = gi;
    }
    long advance = round26_6(pen);
    if (advance > x1)
        x1 = advance;
    if (advance < x0)
        x0 = advance;
    long ascent = t->ascent, descent = t->descent;
    if (inked && -ink_top > ascent)
        ascent = -ink_top;
    if (inked && ink_bottom > descent)
        descent = ink_bottom;
    ext->x0 = (int)x0;
    ext->x1 = (int)x1;
    ext->ascent = (int)ascent;
    ext->descent = (int)descent;
    ext->width = (int)(x1 - x0);
    ext->height = (int)(ascent + descent);
    ext->advance = (int)advance;
    ext->ink_ascent = inked && ink_top < 0 ? (int)-ink_top : 0;
    return ANET_OK;
}

int anet_text_measure(anet_text *t, const char *s, anet_text_extent *ext, anet_error *err)
{
    if (t == NULL || s == NULL || ext == NULL)
        return anet_error_set(err, ANET_EINPUT, "text: measure: NULL argument");
    return layout(t, s, ext, NULL, err);
}

int anet_text_draw(anet_text *t, unsigned char *rgba, int width, int height, int stride, int x,
                   int y, anet_text_anchor anchor, const unsigned char rgb[3], const char *s,
                   anet_text_extent *ext, anet_error *err)
{
    if (t == NULL || rgba == NULL || rgb == NULL || s == NULL)
        return anet_error_set(err, ANET_EINPUT, "text: draw: NULL argument");
    if (width < 1 || height < 1 || stride < 4 * width)
        return anet_error_set(err, ANET_EINPUT,
                              "text: draw: image %d x %d with stride %d: bad size", width, height,
                              stride);
    if (anchor != ANET_TEXT_BASELINE && anchor != ANET_TEXT_TOP_LEFT)
        return anet_error_set(err, ANET_EINPUT, "text: draw: unknown anchor %d", (int)anchor);
    anet_text_extent box;
    int st = layout(t, s, &box, NULL, err);
    if (st != ANET_OK)
        return st;
    blit_target bt = {rgba, width, height, stride, x, y, {rgb[0], rgb[1], rgb[2]}};
    if (anchor == ANET_TEXT_TOP_LEFT) {
        bt.ox = (long)x - box.x0;
        bt.oy = (long)y + box.ascent;
    }
    st = layout(t, s, &box, &bt, err);
    if (st == ANET_OK && ext != NULL)
        *ext = box;
    return st;
}
