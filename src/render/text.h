/* Text drawn into RGBA8 images on the CPU, with FreeType.
 *
 * One anet_text is one font face at one pixel size (glyphs hinted and
 * rendered 8-bit anti-aliased by FreeType). Strings are UTF-8 (invalid bytes
 * are drawn as U+FFFD); one line, no layout beyond kerning. Drawing blends
 * the colour over the image with the glyph coverage as alpha, as the
 * renderer blends its lines (docs/rendering.md, "Heat maps and text").
 *
 * Boxes: a string's box is measured from its pen origin, the point on the
 * baseline where the first glyph starts. It spans the columns [x0, x1) and
 * the rows [-ascent, descent) (rows grow downwards, row 0 the first row
 * below the baseline), and covers both the font's line (ascender,
 * descender, the advance width) and every pixel the glyphs' bitmaps reach,
 * so drawing a string changes no pixel outside its box.
 *
 * An anet_text is not safe to use from two threads at once; separate ones
 * are independent.
 */
#ifndef ANET_TEXT_H
#define ANET_TEXT_H

#include "core/error.h"

typedef struct anet_text anet_text;

typedef struct {
    int x0, x1;        /* columns [x0, x1) from the pen origin (x0 <= 0) */
    int ascent;        /* rows above the baseline (>= 0) */
    int descent;       /* rows below the baseline (>= 0) */
    int width, height; /* x1 - x0, ascent + descent */
    int advance;       /* where the pen ends, pixels from the origin */
    int ink_ascent;    /* rows the ink reaches above the baseline (0: none) */
} anet_text_extent;

typedef enum {
    ANET_TEXT_BASELINE = 0, /* (x, y) is the pen origin on the baseline */
    ANET_TEXT_TOP_LEFT = 1  /* (x, y) is the top-left corner of the box */
} anet_text_anchor;

/* Opens the font file (required: the default font is the scene's, ANET_SCENE_DEFAULT_FONT) at
 * pixel_size pixels per em (1..1000). NULL with err set: ANET_EIO "font 'path': cannot open:
 * <reason>" when the file cannot be read, ANET_EIO "font 'path': not a font
 * FreeType can read ..." when it is not a font, ANET_EINPUT for a bad size,
 * ANET_ENOMEM. */
anet_text *anet_text_alloc(const char *font_path, int pixel_size, anet_error *err);

/* Frees t; NULL is a no-op. */
void anet_text_free(anet_text *t);

/* The font path and pixel size t was opened with. */
const char *anet_text_font_path(const anet_text *t);
int anet_text_pixel_size(const anet_text *t);

/* The font's line: rows above and below the baseline (ascender,
 * descender) at this size; a string's box is at least as tall. */
void anet_text_line(const anet_text *t, int *ascent, int *descent);

/* Measures the box of s (docs above). ANET_OK, ANET_EINPUT for NULL
 * arguments, ANET_EIO if FreeType fails on a glyph. "" has the line's
 * height and zero width. */
int anet_text_measure(anet_text *t, const char *s, anet_text_extent *ext, anet_error *err);

/* Draws s into the image of width x height RGBA8 pixels, row r at
 * rgba + r * stride (bytes), top row first, at (x, y) read as anchor says,
 * in colour rgb (8-bit sRGB): each pixel becomes
 *     out = rgb * a + in * (1 - a),  a = coverage / 255,
 * with the image's alpha composited "over" (opaque stays opaque). Pixels
 * outside the image are clipped. If ext is not NULL it receives the box
 * measured as by anet_text_measure. ANET_OK, ANET_EINPUT, ANET_EIO. */
int anet_text_draw(anet_text *t, unsigned char *rgba, int width, int height, int stride, int x,
                   int y, anet_text_anchor anchor, const unsigned char rgb[3], const char *s,
                   anet_text_extent *ext, anet_error *err);

#endif
