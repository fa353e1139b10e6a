/* PNG files through libpng.
 *
 * Writing: 8-bit RGB or RGBA, rows top to bottom, with tEXt chunks (key,
 * value pairs), written under a temporary name and renamed (io/csv.h), so a
 * failed write leaves no partial file. Reading: any PNG colour type and bit
 * depth, converted to 8-bit RGBA, with its text chunks.
 */
#ifndef ANET_PNG_H
#define ANET_PNG_H

#include "core/error.h"

typedef struct {
    char *key;
    char *value;
} anet_png_text;

/* Writes width x height pixels of `channels` (3: RGB, 4: RGBA) bytes each,
 * row r starting at pixels + r * stride, top row first, and n_text text
 * chunks (keys 1-79 Latin-1 characters, as PNG requires). Returns ANET_OK,
 * ANET_EINPUT for bad arguments, or ANET_EIO (err names the path). */
int anet_png_write(const char *path, const unsigned char *pixels, int width, int height, int stride,
                   int channels, const anet_png_text *text, int n_text, anet_error *err);

typedef struct {
    int width, height;
    unsigned char *rgba; /* width * height * 4 bytes, top row first */
    int n_text;
    anet_png_text *text;
} anet_png_image;

/* The largest image anet_png_read accepts: 8192 x 8192 pixels (256 MiB of
 * RGBA), the largest anet writes, so that a small file with a huge header
 * cannot make a comparison take gigabytes. */
#define ANET_PNG_MAX_PIXELS (8192L * 8192L)

/* Reads a PNG file into img (free with anet_png_image_free). Returns ANET_OK,
 * ANET_EIO if the file cannot be opened or read, or ANET_EINPUT if it is not
 * a PNG, is truncated or corrupt, or has more than ANET_PNG_MAX_PIXELS (err
 * names the path and what is wrong); img is left empty on failure. */
int anet_png_read(const char *path, anet_png_image *img, anet_error *err);

/* Frees what anet_png_read allocated; an empty image is fine. */
void anet_png_image_free(anet_png_image *img);

#endif
