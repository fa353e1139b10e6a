/* Heat maps of per-node values (the stress sigma_mean, docs/rendering.md
 * "Heat maps and text"), drawn on the CPU into RGBA8 images; no GL.
 *
 * A lattice of rows x cols nodes, node n = j * cols + i at lattice place
 * (i, j), becomes an image of (cols * s) x (rows * s) pixels: node (i, j) is
 * the s x s cell at column i and at row j counted from the BOTTOM of the
 * image (j = 0 is the bottom row of cells), as the sheet's y grows upwards
 * and images are stored top row first: the cell's top-left pixel is
 * (x, y) = (i s, (rows - 1 - j) s). Each cell has the colour map's colour of
 * its value over the symmetric range [-r, r] (render/colormap.h: 0 the
 * centre, clamped outside, NaN grey).
 *
 * The composed image (anet_raster_heatmap_image): on a white background, an
 * optional title line at the top, centred; the heat map with a one-pixel
 * frame; to its right a colour bar from -r (bottom) to +r (top) with tick
 * marks at round values (steps of 1, 2, 2.5 or 5 times a power of ten,
 * always including 0), tick labels, and a units label above the bar.
 * Every image here is RGBA8, top row first, opaque.
 */
#ifndef ANET_RASTER_H
#define ANET_RASTER_H

#include <stddef.h>

#include "core/error.h"
#include "render/colormap.h"
#include "render/text.h"

/* Largest image side (pixels), as the renderer's. */
#define ANET_RASTER_MAX_SIDE 16384

/* Most ticks a colour bar carries (at most 4 on each side of 0, and 0). */
#define ANET_RASTER_MAX_TICKS 16

/* The symmetric range r for values: max |v| over the finite values, or 1 if
 * that is 0 or there is none (all NaN or infinite, n = 0). */
double anet_raster_symmetric_range(const double *values, size_t n);

/* The "auto" scale of a lattice heat map of rows x cols nodes: 8 pixels a
 * cell, more on a small sheet so that the map's longer side is at least
 * ANET_RASTER_LATTICE_SIDE pixels (ceil(400 / max(rows, cols))), at most
 * 64; fewer than 8 only where 8 would make that side longer than 8192
 * pixels (floor(8192 / max(rows, cols)), at least 1). A 12 x 12 sheet gets
 * 34 (408 pixels), 50 x 50 gets 8 (400), 2000 x 2000 gets 4. */
#define ANET_RASTER_LATTICE_SIDE 400
int anet_raster_lattice_scale(int rows, int cols);

/* Fills the (cols * scale) x (rows * scale) heat map of values (layout
 * above) into rgba, which points at the area's top-left pixel, rows stride
 * bytes apart; alpha 255. scale >= 1, range > 0 and finite, cm not NULL
 * (anet_colormap_lookup(NULL) for the default). ANET_OK or ANET_EINPUT. */
int anet_raster_heatmap_lattice(unsigned char *rgba, int stride, int rows, int cols,
                                const double *values, int scale, double range,
                                const anet_colormap *cm, anet_error *err);

/* Round tick values for [-r, r]: 0 and +-k step for k = 1 .. n, step the
 * smallest of {1, 2, 2.5, 5} x 10^e with n = floor(r / step) <= max_per_side
 * (1..4). Writes 2n + 1 values, ascending, into ticks (room for
 * ANET_RASTER_MAX_TICKS) and the step into *step (may be NULL); returns the
 * count, 0 if r is not > 0 and finite. */
int anet_raster_ticks(double r, int max_per_side, double *ticks, double *step);

/* The label of tick value v on a bar whose ticks are step apart: as many
 * decimals as the step needs ("0.25", "-1", "0"), U+2212 as the minus sign;
 * "%.3g" style for steps below 1e-6 or values of 1e6 and above. */
void anet_raster_format_tick(double v, double step, char *buf, size_t size);

typedef struct {
    int bar_width;            /* the colour strip, pixels; 0: 16 */
    int bar_height;           /* the colour strip, pixels, >= 2 */
    int tick_length;          /* pixels; 0: 5 */
    const char *units;        /* label above the strip; NULL or "": none */
    const unsigned char *ink; /* 8-bit sRGB of the ticks and text; NULL: dark grey (34, 34, 34) */
} anet_colorbar_desc;

/* Where a colour bar's parts lie, in pixels from the top-left of its box. */
typedef struct {
    int width, height;    /* the box (frame, ticks, labels, units label) */
    int strip_x, strip_y; /* the colour strip's top-left pixel */
    int strip_w, strip_h; /* its size */
    int label_x;          /* pen x of the tick labels */
    int n_ticks;          /* ticks, ascending in value */
    double tick_value[ANET_RASTER_MAX_TICKS];
    int tick_y[ANET_RASTER_MAX_TICKS]; /* the tick's pixel row */
    double range;                      /* the bar spans [-range, range] */
} anet_colorbar_layout;

/* Lays a colour bar for [-range, range] out with font (labels) without
 * drawing. The strip's row y (0 = top) shows the value at its centre,
 * range (1 - 2 (y + 0.5) / strip_h); a tick of value v sits on row
 * floor((range - v) / (2 range) strip_h), clamped into the strip. ANET_OK or
 * ANET_EINPUT (bad sizes or range), ANET_EIO (font). */
int anet_raster_colorbar_layout(const anet_colorbar_desc *d, double range, anet_text *font,
                                anet_colorbar_layout *lay, anet_error *err);

/* Draws that colour bar with its box's top-left at (x, y) of the image
 * (width x height, stride bytes a row; parts outside are clipped) in map
 * cm. lay (may be NULL) receives the layout, relative to (x, y). */
int anet_raster_colorbar(unsigned char *rgba, int width, int height, int stride, int x, int y,
                         const anet_colorbar_desc *d, double range, const anet_colormap *cm,
                         anet_text *font, anet_colorbar_layout *lay, anet_error *err);

typedef struct {
    int rows, cols;       /* lattice rows (j) and columns (i), >= 1 */
    const double *values; /* rows * cols, node n = j * cols + i */
    int scale;            /* pixels per node side; 0: 1 */
    double range;         /* r of [-r, r]; 0: anet_raster_symmetric_range */
    const char *colormap; /* NULL or "": "coolwarm" */
    const char *title;    /* line above the map, e.g. "t = 2000, f = 3"; NULL or "": none */
    const char *units;    /* e.g. "sigma_mean (K b^2)"; NULL or "": none */
    const char *font;     /* the font file (required) */
    int font_size;        /* pixels; 0: 14 */
    int margin;           /* pixels around and between the parts; 0: 16 (at least 2) */
    int bar_width;        /* colour strip width, pixels; 0: 16 */
    int bar_min_height;   /* the strip is as tall as the map, at least this; 0: 160 */
    int no_colorbar;      /* 1: the map alone (and its title), no colour bar */
    int axes;             /* 1: the lattice map's i axis below it and j axis left of it:
                             tick marks at the labelled cells' centres, labels, "i", "j"
                             (docs/rendering.md "Axes"); not with map */
    /* optional: a map drawn elsewhere (the network layout, drawn by the
     * renderer) in place of the lattice cells: map_w x map_h RGBA8 pixels,
     * top row first, 4 * map_w bytes a row. rows, cols and scale are then
     * not used, nor values when range > 0. */
    const unsigned char *map;
    int map_w, map_h;
} anet_heatmap_desc;

/* Where the parts of a composed heat-map image lie (image pixels). */
typedef struct {
    int width, height;
    int map_x, map_y, map_w, map_h; /* the heat map's top-left and size */
    int bar_x, bar_y;               /* the colour bar's box top-left */
    anet_colorbar_layout bar;       /* the bar, relative to (bar_x, bar_y) */
    int title_x, title_y;           /* the title box's top-left (if any) */
    int step_i, step_j;             /* with axes: every step_i-th column and step_j-th row
                                       labelled (0, step, 2 step, ...); 0: no axes */
    double range;                   /* the r used */
} anet_heatmap_layout;

/* The composed heat-map image of d (layout above): a malloc'd buffer of
 * *width x *height RGBA8 pixels, top row first, rows 4 * *width bytes apart,
 * that the caller frees with free() (write it with anet_png_write(path,
 * pixels, w, h, 4 * w, 4, ...)). lay (may be NULL) receives where the parts
 * are. NULL with err set: ANET_EINPUT (bad description, unknown colour map,
 * image too large), ANET_EIO (font), ANET_ENOMEM. */
unsigned char *anet_raster_heatmap_image(const anet_heatmap_desc *d, int *width, int *height,
                                         anet_heatmap_layout *lay, anet_error *err);

#endif
