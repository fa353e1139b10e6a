#include "render/raster.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* Colours of the parts that are not data (8-bit sRGB). */
static const unsigned char ink_rgb[3] = {34, 34, 34};   /* text, tick marks */
static const unsigned char frame_rgb[3] = {64, 64, 64}; /* frames around map and strip */

/* Gap between a tick mark's end and its label, and below the units label. */
#define LABEL_GAP 3
#define UNITS_GAP 4

double anet_raster_symmetric_range(const double *values, size_t n)
{
    double r = 0.0;
    if (values != NULL)
        for (size_t k = 0; k < n; k++)
            if (isfinite(values[k]) && fabs(values[k]) > r)
                r = fabs(values[k]);
    return r > 0.0 ? r : 1.0;
}

static void put_pixel(unsigned char *rgba, int width, int height, int stride, long x, long y,
                      const unsigned char rgb[3])
{
    if (x < 0 || y < 0 || x >= width || y >= height)
        return;
    unsigned char *p = rgba + (size_t)y * (size_t)stride + 4 * (size_t)x;
    p[0] = rgb[0];
    p[1] = rgb[1];
    p[2] = rgb[2];
    p[3] = 255;
}

/* The one-pixel outline of the rectangle [x0, x1] x [y0, y1] (inclusive). */
static void draw_outline(unsigned char *rgba, int width, int height, int stride, long x0, long y0,
                         long x1, long y1, const unsigned char rgb[3])
{
    for (long x = x0; x <= x1; x++) {
        put_pixel(rgba, width, height, stride, x, y0, rgb);
        put_pixel(rgba, width, height, stride, x, y1, rgb);
    }
    for (long y = y0; y <= y1; y++) {
        put_pixel(rgba, width, height, stride, x0, y, rgb);
        put_pixel(rgba, width, height, stride, x1, y, rgb);
    }
}

int anet_raster_heatmap_lattice(unsigned char *rgba, int stride, int rows, int cols,
                                const double *values, int scale, double range,
                                const anet_colormap *cm, anet_error *err)
{
    if (rgba == NULL || values == NULL || cm == NULL)
        return anet_error_set(err, ANET_EINPUT, "heat map: NULL argument");
    if (rows < 1 || cols < 1 || scale < 1)
        return anet_error_set(err, ANET_EINPUT,
                              "heat map: %d x %d nodes at scale %d: need at least 1 x 1 at 1", rows,
                              cols, scale);
    if ((int64_t)cols * scale > ANET_RASTER_MAX_SIDE ||
        (int64_t)rows * scale > ANET_RASTER_MAX_SIDE)
        return anet_error_set(err, ANET_EINPUT,
                              "heat map: %d x %d nodes at scale %d exceed %d pixels a side", rows,
                              cols, scale, ANET_RASTER_MAX_SIDE);
    int w = cols * scale;
    if ((int64_t)stride < 4 * (int64_t)w)
        return anet_error_set(err, ANET_EINPUT, "heat map: stride %d below %d bytes", stride,
                              4 * w);
    if (!(range > 0.0) || !isfinite(range))
        return anet_error_set(err, ANET_EINPUT, "heat map: range %g: must be > 0 and finite",
                              range);
    for (int j = 0; j < rows; j++) {
        /* node row j is the band of pixel rows starting at (rows - 1 - j) scale */
        unsigned char *band = rgba + (size_t)(rows - 1 - j) * (size_t)scale * (size_t)stride;
        for (int i = 0; i < cols; i++) {
            unsigned char c[3];
            anet_colormap_symmetric_u8(cm, values[(size_t)j * (size_t)cols + (size_t)i], range, c);
            unsigned char *p = band + 4 * (size_t)i * (size_t)scale;
            for (int s = 0; s < scale; s++, p += 4) {
                p[0] = c[0];
                p[1] = c[1];
                p[2] = c[2];
                p[3] = 255;
            }
        }
        for (int s = 1; s < scale; s++)
            memcpy(band + (size_t)s * (size_t)stride, band, 4 * (size_t)w);
    }
    return ANET_OK;
}

int anet_raster_ticks(double r, int max_per_side, double *ticks, double *step)
{
    if (!(r > 0.0) || !isfinite(r) || ticks == NULL)
        return 0;
    if (max_per_side < 1)
        max_per_side = 1;
    if (max_per_side > 4)
        max_per_side = 4;
    static const double mantissa[4] = {1.0, 2.0, 2.5, 5.0};
    /* Steps grow from below r / max_per_side / 10 until at most max_per_side
     * fit in r; the tolerance keeps r = 0.3, step 0.1 at three steps. */
    int e = (int)floor(log10(r / max_per_side)) - 1;
    double s = 0.0, n = 0.0;
    for (int found = 0; !found; e++)
        for (int m = 0; m < 4 && !found; m++) {
            s = mantissa[m] * pow(10.0, e);
            if (!(s > 0.0))
                continue;
            n = floor(r / s * (1.0 + 1e-9));
            found = n <= max_per_side;
        }
    int k_max = (int)n;
    for (int k = -k_max; k <= k_max; k++)
        ticks[k + k_max] = k * s;
    if (step != NULL)
        *step = s;
    return 2 * k_max + 1;
}

void anet_raster_format_tick(double v, double step, char *buf, size_t size)
{
    if (size == 0)
        return;
    if (v == 0.0 || (step > 0.0 && fabs(v) < 1e-6 * step)) {
        snprintf(buf, size, "0");
        return;
    }
    int decimals = 0;
    if (step > 0.0 && isfinite(step)) {
        int e = (int)floor(log10(step) + 1e-9);
        double m = step / pow(10.0, e);
        decimals = fabs(m - 2.5) < 1e-6 ? 1 - e : -e;
        if (decimals < 0)
            decimals = 0;
    }
    char num[64];
    if (decimals > 6 || fabs(v) >= 1e6)
        snprintf(num, sizeof num, "%.3g", fabs(v));
    else
        snprintf(num, sizeof num, "%.*f", decimals, fabs(v));
    snprintf(buf, size, "%s%s", v < 0.0 ? "\xE2\x88\x92" : "", num); /* U+2212 minus */
}

/* What drawing a colour bar needs besides its layout. */
typedef struct {
    char label[ANET_RASTER_MAX_TICKS][64];
    int baseline[ANET_RASTER_MAX_TICKS]; /* box rows */
    int has_units;
    int tick_length;
} colorbar_extra;

static int colorbar_layout(const anet_colorbar_desc *d, double range, anet_text *font,
                           anet_colorbar_layout *lay, colorbar_extra *ex, anet_error *err)
{
    if (d == NULL || font == NULL || lay == NULL)
        return anet_error_set(err, ANET_EINPUT, "colour bar: NULL argument");
    int bw = d->bar_width == 0 ? 16 : d->bar_width;
    int tl = d->tick_length == 0 ? 5 : d->tick_length;
    if (bw < 1 || bw > ANET_RASTER_MAX_SIDE || d->bar_height < 2 ||
        d->bar_height > ANET_RASTER_MAX_SIDE || tl < 1 || tl > 1000)
        return anet_error_set(err, ANET_EINPUT,
                              "colour bar: bar %d x %d, ticks %d: need width 1..%d, height 2..%d, "
                              "ticks 1..1000 pixels",
                              d->bar_width, d->bar_height, d->tick_length, ANET_RASTER_MAX_SIDE,
                              ANET_RASTER_MAX_SIDE);
    if (!(range > 0.0) || !isfinite(range))
        return anet_error_set(err, ANET_EINPUT, "colour bar: range %g: must be > 0 and finite",
                              range);
    memset(lay, 0, sizeof *lay);
    memset(ex, 0, sizeof *ex);
    ex->tick_length = tl;
    int h = d->bar_height;
    lay->strip_w = bw;
    lay->strip_h = h;
    lay->range = range;

    int asc, desc;
    anet_text_line(font, &asc, &desc);
    int line_h = asc + desc > 0 ? asc + desc : 1;
    /* Labels at least 1.5 lines apart: n per side <= (h / 2) / (1.5 line). */
    double step;
    lay->n_ticks = anet_raster_ticks(range, h / (3 * line_h), lay->tick_value, &step);

    anet_text_extent e;
    int st = anet_text_measure(font, "0", &e, err);
    if (st != ANET_OK)
        return st;
    int digit = e.ink_ascent > 0 ? e.ink_ascent : (7 * asc) / 10;

    /* Rows relative to the strip's top first; the strip's place follows. */
    int top = 0, bottom = h + 1, right = 0;
    int row[ANET_RASTER_MAX_TICKS];
    for (int k = 0; k < lay->n_ticks; k++) {
        double v = lay->tick_value[k];
        int r = (int)floor((range - v) / (2.0 * range) * h);
        row[k] = r < 0 ? 0 : r > h - 1 ? h - 1 : r;
        anet_raster_format_tick(v, step, ex->label[k], sizeof ex->label[k]);
        st = anet_text_measure(font, ex->label[k], &e, err);
        if (st != ANET_OK)
            return st;
        int bl = row[k] + (digit + 1) / 2; /* digits' ink centred on the tick row */
        ex->baseline[k] = bl;
        if (bl - e.ascent < top)
            top = bl - e.ascent;
        if (bl + e.descent > bottom)
            bottom = bl + e.descent;
        if (e.x1 > right)
            right = e.x1;
    }
    int units_h = 0, units_w = 0;
    if (d->units != NULL && d->units[0] != '\0') {
        st = anet_text_measure(font, d->units, &e, err);
        if (st != ANET_OK)
            return st;
        ex->has_units = 1;
        units_h = e.height + UNITS_GAP;
        units_w = e.width;
    }
    lay->strip_x = 1; /* the frame's column lies left of it */
    lay->strip_y = units_h + (-top > 1 ? -top : 1);
    lay->label_x = lay->strip_x + bw + tl + LABEL_GAP;
    int w = lay->label_x + right;
    if (lay->strip_x + bw + tl > w)
        w = lay->strip_x + bw + tl;
    if (units_w > w)
        w = units_w;
    lay->width = w;
    lay->height = lay->strip_y + bottom;
    for (int k = 0; k < lay->n_ticks; k++) {
        lay->tick_y[k] = lay->strip_y + row[k];
        ex->baseline[k] += lay->strip_y;
    }
    return ANET_OK;
}

int anet_raster_colorbar_layout(const anet_colorbar_desc *d, double range, anet_text *font,
                                anet_colorbar_layout *lay, anet_error *err)
{
    colorbar_extra ex;
    return colorbar_layout(d, range, font, lay, &ex, err);
}

int anet_raster_colorbar(unsigned char *rgba, int width, int height, int stride, int x, int y,
                         const anet_colorbar_desc *d, double range, const anet_colormap *cm,
                         anet_text *font, anet_colorbar_layout *lay, anet_error *err)
{
    if (rgba == NULL || cm == NULL)
        return anet_error_set(err, ANET_EINPUT, "colour bar: NULL argument");
    if (width < 1 || height < 1 || (int64_t)stride < 4 * (int64_t)width)
        return anet_error_set(err, ANET_EINPUT,
                              "colour bar: image %d x %d with stride %d: bad size", width, height,
                              stride);
    anet_colorbar_layout l;
    colorbar_extra ex;
    int st = colorbar_layout(d, range, font, &l, &ex, err);
    if (st != ANET_OK)
        return st;
    const unsigned char *ink = d->ink != NULL ? d->ink : ink_rgb;
    long sx = (long)x + l.strip_x, sy = (long)y + l.strip_y;
    for (int r = 0; r < l.strip_h; r++) {
        double v = range * (1.0 - 2.0 * (r + 0.5) / l.strip_h);
        unsigned char c[3];
        anet_colormap_symmetric_u8(cm, v, range, c);
        for (int i = 0; i < l.strip_w; i++)
            put_pixel(rgba, width, height, stride, sx + i, sy + r, c);
    }
    draw_outline(rgba, width, height, stride, sx - 1, sy - 1, sx + l.strip_w, sy + l.strip_h,
                 frame_rgb);
    for (int k = 0; k < l.n_ticks; k++) {
        long ty = (long)y + l.tick_y[k];
        for (int i = 0; i < ex.tick_length; i++)
            put_pixel(rgba, width, height, stride, sx + l.strip_w + i, ty, ink);
        st = anet_text_draw(font, rgba, width, height, stride, x + l.label_x, y + ex.baseline[k],
                            ANET_TEXT_BASELINE, ink, ex.label[k], NULL, err);
        if (st != ANET_OK)
            return st;
    }
    if (ex.has_units) {
        st = anet_text_draw(font, rgba, width, height, stride, x, y, ANET_TEXT_TOP_LEFT, ink,
                            d->units, NULL, err);
        if (st != ANET_OK)
            return st;
    }
    if (lay != NULL)
        *lay = l;
    return ANET_OK;
}

int anet_raster_lattice_scale(int rows, int cols)
{
    int n = rows > cols ? rows : cols;
    if (n < 1)
        return 8;
    int s = (ANET_RASTER_LATTICE_SIDE + n - 1) / n;
    s = s < 8 ? 8 : s > 64 ? 64 : s;
    if ((int64_t)s * n > 8192)
        s = 8192 / n > 1 ? 8192 / n : 1;
    return s;
}

/* Tick marks of the axes: this long, outwards from the map's frame. */
#define AXIS_TICK 4

/* The lattice map's axes (anet_heatmap_desc.axes): label steps and the
 * room they take beside the map's frame. */
typedef struct {
    int step_i, step_j;
    int left, below; /* pixels left of the map (frame included), below it */
    int label_w;     /* the widest j label */
    int line;        /* the font's line */
    int digit;       /* the digits' ink height */
} axes_layout;

/* The smallest step of 1, 2 or 5 times a power of ten whose cells span at
 * least min_px pixels at scale. */
static int axis_step(double min_px, int scale)
{
    for (long p = 1;; p *= 10)
        for (int m = 1; m <= 5; m += m == 2 ? 3 : 1) {
            long st = m * p;
            if ((double)st * scale >= min_px || st >= 100000000L)
                return (int)st;
        }
}

/* Labels at least 2.5 em apart (and the widest i label 1 em clear of the
 * next; j labels a line and half an em apart). */
static int axes_layout_of(const anet_heatmap_desc *d, int scale, anet_text *font, axes_layout *ax,
                          anet_error *err)
{
    memset(ax, 0, sizeof *ax);
    int asc, desc, em = anet_text_pixel_size(font);
    anet_text_line(font, &asc, &desc);
    ax->line = asc + desc;
    char buf[32];
    anet_text_extent e;
    snprintf(buf, sizeof buf, "%d", d->cols - 1);
    int st = anet_text_measure(font, buf, &e, err);
    if (st != ANET_OK)
        return st;
    ax->step_i = axis_step(fmax(e.width + em, 2.5 * em), scale);
    ax->step_j = axis_step(fmax(ax->line + 0.5 * em, 2.5 * em), scale);
    for (int j = 0; j < d->rows; j += ax->step_j) {
        snprintf(buf, sizeof buf, "%d", j);
        if ((st = anet_text_measure(font, buf, &e, err)) != ANET_OK)
            return st;
        ax->label_w = e.width > ax->label_w ? e.width : ax->label_w;
    }
    if ((st = anet_text_measure(font, "0", &e, err)) != ANET_OK)
        return st;
    ax->digit = e.ink_ascent > 0 ? e.ink_ascent : (7 * asc) / 10;
    anet_text_extent ej;
    if ((st = anet_text_measure(font, "j", &ej, err)) != ANET_OK)
        return st;
    /* frame, tick, gap, labels, two gaps, "j" */
    ax->left = 1 + AXIS_TICK + LABEL_GAP + ax->label_w + 2 * LABEL_GAP + ej.width;
    /* frame, tick, gap, a line of labels, gap, a line for "i" */
    ax->below = 1 + AXIS_TICK + LABEL_GAP + ax->line + LABEL_GAP + ax->line;
    return ANET_OK;
}

/* Draws the axes of ax around the map whose top-left pixel is (mx, my). */
static int draw_axes(unsigned char *rgba, int w, int h, int stride, const anet_heatmap_desc *d,
                     int scale, long mx, long my, const axes_layout *ax, anet_text *font,
                     anet_error *err)
{
    int map_w = d->cols * scale, map_h = d->rows * scale, st = ANET_OK;
    long below = my + map_h + 1; /* the first row under the frame */
    char buf[32];
    anet_text_extent e;
    for (int i = 0; i < d->cols && st == ANET_OK; i += ax->step_i) {
        long x = mx + (long)i * scale + scale / 2;
        for (int k = 0; k < AXIS_TICK; k++)
            put_pixel(rgba, w, h, stride, x, below + k, ink_rgb);
        snprintf(buf, sizeof buf, "%d", i);
        if ((st = anet_text_measure(font, buf, &e, err)) == ANET_OK)
            st = anet_text_draw(font, rgba, w, h, stride, (int)(x - e.width / 2),
                                (int)(below + AXIS_TICK + LABEL_GAP), ANET_TEXT_TOP_LEFT, ink_rgb,
                                buf, NULL, err);
    }
    long left = mx - 2; /* the first column left of the frame */
    for (int j = 0; j < d->rows && st == ANET_OK; j += ax->step_j) {
        long y = my + (long)(d->rows - 1 - j) * scale + scale / 2;
        for (int k = 0; k < AXIS_TICK; k++)
            put_pixel(rgba, w, h, stride, left - k, y, ink_rgb);
        snprintf(buf, sizeof buf, "%d", j);
        if ((st = anet_text_measure(font, buf, &e, err)) == ANET_OK)
            st = anet_text_draw(
                font, rgba, w, h, stride, (int)(left - AXIS_TICK - LABEL_GAP + 1 - e.x1),
                (int)(y + (ax->digit + 1) / 2), ANET_TEXT_BASELINE, ink_rgb, buf, NULL, err);
    }
    if (st == ANET_OK && (st = anet_text_measure(font, "i", &e, err)) == ANET_OK)
        st = anet_text_draw(font, rgba, w, h, stride, (int)(mx + map_w / 2 - e.width / 2),
                            (int)(below + AXIS_TICK + 2 * LABEL_GAP + ax->line), ANET_TEXT_TOP_LEFT,
                            ink_rgb, "i", NULL, err);
    if (st == ANET_OK && (st = anet_text_measure(font, "j", &e, err)) == ANET_OK)
        st = anet_text_draw(font, rgba, w, h, stride,
                            (int)(left - AXIS_TICK - 3 * LABEL_GAP + 1 - ax->label_w - e.x1),
                            (int)(my + map_h / 2 + (ax->digit + 1) / 2), ANET_TEXT_BASELINE,
                            ink_rgb, "j", NULL, err);
    return st;
}

/* The composed image once the font is open; frees nothing it did not make. */
static unsigned char *compose(const anet_heatmap_desc *d, const anet_colormap *cm, int scale,
                              double range, int margin, anet_text *font, int *width, int *height,
                              anet_heatmap_layout *lay, anet_error *err)
{
    int map_w = d->map != NULL ? d->map_w : d->cols * scale;
    int map_h = d->map != NULL ? d->map_h : d->rows * scale;
    int has_title = d->title != NULL && d->title[0] != '\0';
    anet_text_extent te = {0};
    if (has_title && anet_text_measure(font, d->title, &te, err) != ANET_OK)
        return NULL;

    anet_colorbar_desc cb = {0};
    int min_h = d->bar_min_height == 0 ? 160 : d->bar_min_height;
    cb.bar_width = d->bar_width;
    cb.bar_height = map_h > min_h ? map_h : min_h;
    cb.units = d->units;
    anet_colorbar_layout bl;
    memset(&bl, 0, sizeof bl);
    colorbar_extra ex;
    if (!d->no_colorbar && colorbar_layout(&cb, range, font, &bl, &ex, err) != ANET_OK)
        return NULL;

    axes_layout ax = {0};
    int axes = d->axes && d->map == NULL;
    if (axes && axes_layout_of(d, scale, font, &ax, err) != ANET_OK)
        return NULL;

    anet_heatmap_layout l;
    memset(&l, 0, sizeof l);
    l.range = range;
    l.bar = bl;
    l.step_i = ax.step_i;
    l.step_j = ax.step_j;
    int64_t top = margin + (has_title ? te.height + margin / 2 : 0);
    int64_t map_y = top + (bl.strip_y > 1 ? bl.strip_y : 1); /* room for the map's frame */
    int64_t map_x = margin + (axes ? ax.left : 0);
    int64_t bar_x = map_x + map_w + margin + 1 - bl.strip_x; /* frames `margin` apart */
    int64_t bar_y = map_y - bl.strip_y;
    int64_t w = d->no_colorbar ? map_x + map_w + 1 + margin : bar_x + bl.width + margin;
    if (has_title && te.width + 2 * (int64_t)margin > w)
        w = te.width + 2 * (int64_t)margin;
    int64_t h = map_y + map_h + (axes ? ax.below : 1);
    if (!d->no_colorbar && bar_y + bl.height > h)
        h = bar_y + bl.height;
    h += margin;
    if (w > ANET_RASTER_MAX_SIDE || h > ANET_RASTER_MAX_SIDE) {
        anet_error_set(err, ANET_EINPUT, "heat map: image %lld x %lld exceeds %d pixels a side",
                       (long long)w, (long long)h, ANET_RASTER_MAX_SIDE);
        return NULL;
    }
    l.width = (int)w;
    l.height = (int)h;
    l.map_x = (int)map_x;
    l.map_y = (int)map_y;
    l.map_w = map_w;
    l.map_h = map_h;
    l.bar_x = (int)bar_x;
    l.bar_y = (int)bar_y;
    l.title_x = has_title ? (int)((w - te.width) / 2) : 0;
    l.title_y = has_title ? margin : 0;

    size_t stride = 4 * (size_t)w;
    unsigned char *rgba = malloc(stride * (size_t)h);
    if (rgba == NULL) {
        anet_error_set(err, ANET_ENOMEM, "heat map: no memory for a %lld x %lld image",
                       (long long)w, (long long)h);
        return NULL;
    }
    memset(rgba, 255, stride * (size_t)h); /* white, opaque */
    int st = ANET_OK;
    if (d->map != NULL)
        for (int j = 0; j < map_h; j++)
            memcpy(rgba + (size_t)(map_y + j) * stride + 4 * (size_t)map_x,
                   d->map + (size_t)j * 4 * (size_t)map_w, 4 * (size_t)map_w);
    else
        st = anet_raster_heatmap_lattice(rgba + (size_t)map_y * stride + 4 * (size_t)map_x,
                                         (int)stride, d->rows, d->cols, d->values, scale, range, cm,
                                         err);
    if (st == ANET_OK) {
        draw_outline(rgba, l.width, l.height, (int)stride, map_x - 1, map_y - 1, map_x + map_w,
                     map_y + map_h, frame_rgb);
        if (!d->no_colorbar)
            st = anet_raster_colorbar(rgba, l.width, l.height, (int)stride, l.bar_x, l.bar_y, &cb,
                                      range, cm, font, NULL, err);
    }
    if (st == ANET_OK && axes)
        st =
            draw_axes(rgba, l.width, l.height, (int)stride, d, scale, map_x, map_y, &ax, font, err);
    if (st == ANET_OK && has_title)
        st = anet_text_draw(font, rgba, l.width, l.height, (int)stride, l.title_x, l.title_y,
                            ANET_TEXT_TOP_LEFT, ink_rgb, d->title, NULL, err);
    if (st != ANET_OK) {
        free(rgba);
        return NULL;
    }
    *width = l.width;
    *height = l.height;
    if (lay != NULL)
        *lay = l;
    return rgba;
}

unsigned char *anet_raster_heatmap_image(const anet_heatmap_desc *d, int *width, int *height,
                                         anet_heatmap_layout *lay, anet_error *err)
{
    if (d == NULL || width == NULL || height == NULL ||
        (d->values == NULL && (d->map == NULL || d->range == 0.0))) {
        anet_error_set(err, ANET_EINPUT, "heat map: NULL argument");
        return NULL;
    }
    int scale = d->scale == 0 ? 1 : d->scale;
    if (d->map != NULL) {
        if (d->map_w < 1 || d->map_h < 1 || d->map_w > ANET_RASTER_MAX_SIDE ||
            d->map_h > ANET_RASTER_MAX_SIDE) {
            anet_error_set(err, ANET_EINPUT,
                           "heat map: map of %d x %d pixels: each side must be "
                           "in [1, %d]",
                           d->map_w, d->map_h, ANET_RASTER_MAX_SIDE);
            return NULL;
        }
    } else if (d->rows < 1 || d->cols < 1 || scale < 1) {
        anet_error_set(err, ANET_EINPUT,
                       "heat map: %d x %d nodes at scale %d: need at least 1 x 1 at 1", d->rows,
                       d->cols, d->scale);
        return NULL;
    }
    if (d->map == NULL && ((int64_t)d->cols * scale > ANET_RASTER_MAX_SIDE ||
                           (int64_t)d->rows * scale > ANET_RASTER_MAX_SIDE)) {
        anet_error_set(err, ANET_EINPUT,
                       "heat map: %d x %d nodes at scale %d exceed %d pixels a side", d->rows,
                       d->cols, scale, ANET_RASTER_MAX_SIDE);
        return NULL;
    }
    double range = d->range;
    if (range == 0.0)
        range = anet_raster_symmetric_range(d->values, (size_t)d->rows * (size_t)d->cols);
    if (!(range > 0.0) || !isfinite(range)) {
        anet_error_set(err, ANET_EINPUT,
                       "heat map: range %g: must be > 0 and finite (0: from "
                       "the data)",
                       d->range);
        return NULL;
    }
    const anet_colormap *cm = anet_colormap_lookup(d->colormap);
    if (cm == NULL) {
        char known[256] = "";
        for (int i = 0; anet_colormap_at(i) != NULL; i++) {
            size_t used = strlen(known);
            snprintf(known + used, sizeof known - used, "%s%s", i > 0 ? ", " : "",
                     anet_colormap_at(i)->name);
        }
        anet_error_set(err, ANET_EINPUT, "heat map: unknown colour map '%s' (known: %s)",
                       d->colormap, known);
        return NULL;
    }
    int margin = d->margin == 0 ? 16 : d->margin;
    if (margin < 2 || margin > 1000) {
        anet_error_set(err, ANET_EINPUT, "heat map: margin %d: must be 0 (16) or 2..1000",
                       d->margin);
        return NULL;
    }
    if (d->bar_min_height < 0 || d->bar_min_height > ANET_RASTER_MAX_SIDE) {
        anet_error_set(err, ANET_EINPUT, "heat map: bar_min_height %d: must be 0..%d",
                       d->bar_min_height, ANET_RASTER_MAX_SIDE);
        return NULL;
    }
    anet_text *font = anet_text_alloc(d->font, d->font_size == 0 ? 14 : d->font_size, err);
    if (font == NULL)
        return NULL;
    unsigned char *rgba = compose(d, cm, scale, range, margin, font, width, height, lay, err);
    anet_text_free(font);
    return rgba;
}
