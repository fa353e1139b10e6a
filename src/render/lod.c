/* The links' level of detail (render/lod.h): the colour and coverage of
 * each triangle of a draw list from its links. */
#include "render/lod.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define DEFAULT_WIDTH 2.0 /* the renderer's link width when desc->link_width is 0 */

double anet_lod_threshold(double link_width)
{
    double w = link_width > 0.0 ? link_width : DEFAULT_WIDTH;
    double s = sqrt(3.0) * (w - 1.0);
    return s < 1.0 ? 1.0 : s > 2.0 ? 2.0 : s;
}

double anet_lod_coverage(double r, double link_width)
{
    double w = link_width > 0.0 ? link_width : DEFAULT_WIDTH;
    if (!(r > 0.0))
        return 1.0;
    /* as links.frag: half width h >= 1/2, opacity o = min(w, 1); coverage
     * o on [0, a0], o (b0 - t) on [a0, b0], 0 beyond, t the distance to
     * the line */
    double h = 0.5 * (w > 1.0 ? w : 1.0), o = w < 1.0 ? w : 1.0;
    double a0 = h - 0.5, b0 = h + 0.5;
    /* the points of the triangle at distance t from the nearest edge have
     * density 2 (r - t) / r^2 on [0, r]: with G(x) = int_0^x (r - t) dt and
     * H(x) = int_0^x t (r - t) dt, the mean coverage is 2/r^2 times
     * o G(min(r, a0)) + o int_a0^min(r, b0) (b0 - t)(r - t) dt */
#define G(x) (r * (x)-0.5 * (x) * (x))
#define H(x) (0.5 * r * (x) * (x) - (x) * (x) * (x) / 3.0)
    double m1 = r < a0 ? r : a0, in = o * G(m1);
    if (r > a0) {
        double m2 = r < b0 ? r : b0;
        in += o * (b0 * (G(m2) - G(a0)) - (H(m2) - H(a0)));
    }
#undef G
#undef H
    double nearest = 2.0 * in / (r * r);
    double poisson = 1.0 - exp(-2.0 * h * o / r);
    double c = nearest > poisson ? nearest : poisson;
    return c < 0.0 ? 0.0 : c > 1.0 ? 1.0 : c;
}

int anet_lod_face_links(int n_nodes, int n_links, const int *a, const int *b, int n_faces,
                        const int *faces, int **out, anet_error *err)
{
    *out = NULL;
    if (n_faces <= 0)
        return ANET_OK;
    for (int l = 0; l < n_links; l++)
        if (a[l] < 0 || a[l] >= n_nodes || b[l] < 0 || b[l] >= n_nodes)
            return anet_error_set(err, ANET_EINPUT,
                                  "lod: link %d joins nodes %d and %d, outside [0, %d)", l, a[l],
                                  b[l], n_nodes);
    for (int k = 0; k < 3 * n_faces; k++)
        if (faces[k] < 0 || faces[k] >= n_nodes)
            return anet_error_set(err, ANET_EINPUT,
                                  "lod: triangle %d has corner %d, outside [0, %d)", k / 3,
                                  faces[k], n_nodes);
    /* the links by their lower node: first[m] .. first[m + 1] - 1 in `by` */
    int *first = calloc((size_t)n_nodes + 1, sizeof *first);
    int *by = malloc((size_t)(n_links > 0 ? n_links : 1) * sizeof *by);
    int *fl = malloc(3 * (size_t)n_faces * sizeof *fl);
    if (first == NULL || by == NULL || fl == NULL) {
        free(first);
        free(by);
        free(fl);
        return anet_error_set(err, ANET_ENOMEM, "lod: no memory for the links of %d triangles",
                              n_faces);
    }
    for (int l = 0; l < n_links; l++)
        first[(a[l] < b[l] ? a[l] : b[l]) + 1]++;
    for (int m = 0; m < n_nodes; m++)
        first[m + 1] += first[m];
    for (int l = 0; l < n_links; l++) {
        int m = a[l] < b[l] ? a[l] : b[l];
        by[first[m]++] = l;
    }
    for (int m = n_nodes; m > 0; m--) /* back to the starts */
        first[m] = first[m - 1];
    first[0] = 0;
    for (int f = 0; f < n_faces; f++)
        for (int e = 0; e < 3; e++) {
            int p = faces[3 * f + e], q = faces[3 * f + (e + 1) % 3];
            int m = p < q ? p : q, o = p < q ? q : p, found = -1;
            for (int k = first[m]; k < first[m + 1] && found < 0; k++) {
                int l = by[k];
                if ((a[l] < b[l] ? b[l] : a[l]) == o)
                    found = l;
            }
            fl[3 * f + e] = found;
        }
    free(first);
    free(by);
    *out = fl;
    return ANET_OK;
}

static unsigned char byte_of(double v)
{
    return (unsigned char)lround(255.0 * (v < 0.0 ? 0.0 : v > 1.0 ? 1.0 : v));
}

void anet_lod_face_colors(const anet_draw_list *dl, const int *face_links,
                          const anet_render_desc *desc, double px_per_b, unsigned char *rgba)
{
    const float *colors[3] = {desc->passive, desc->active_on, desc->active_off};
    const double *x = dl->x, *y = dl->y;
    for (int f = 0; f < dl->n_faces; f++) {
        const int *c = dl->faces + 3 * f;
        /* the links' mean colour: at these scales a link's ink is mostly
         * its round caps, w wide whatever its length */
        double sum[3] = {0.0, 0.0, 0.0}, perimeter = 0.0;
        int n = 0;
        for (int e = 0; e < 3; e++) {
            int p = c[e], q = c[(e + 1) % 3], l = face_links[3 * f + e];
            double dx = x[q] - x[p], dy = y[q] - y[p], len = sqrt(dx * dx + dy * dy);
            perimeter += len;
            if (l < 0)
                continue;
            const float *rgb =
                colors[dl->category[l] <= ANET_LINK_ACTIVE_OFF ? dl->category[l] : 0];
            for (int k = 0; k < 3; k++)
                sum[k] += rgb[k];
            n++;
        }
        unsigned char *out = rgba + 4 * (size_t)f;
        if (n == 0) {
            out[0] = out[1] = out[2] = out[3] = 0;
            continue;
        }
        double area = 0.5 * fabs((x[c[1]] - x[c[0]]) * (y[c[2]] - y[c[0]]) -
                                 (x[c[2]] - x[c[0]]) * (y[c[1]] - y[c[0]]));
        /* the inradius 2 A / P, on screen */
        double r = perimeter > 0.0 ? 2.0 * area / perimeter * px_per_b : 0.0;
        double alpha = anet_lod_coverage(r, desc->link_width) * n / 3.0;
        for (int k = 0; k < 3; k++)
            out[k] = byte_of(sum[k] / n);
        out[3] = byte_of(alpha);
    }
}

int anet_lod_step(double px_per_b, double link_width)
{
    double t = anet_lod_threshold(link_width);
    if (!(px_per_b > 0.0) || px_per_b * 2.0 > t)
        return 1;
    double k = floor(t / px_per_b);
    return k > 1e6 ? 1000000 : (int)k;
}

void anet_lod_coarse_free(anet_lod_coarse *c)
{
    if (c == NULL)
        return;
    free(c->faces);
    free(c->cell_of);
    free(c->sums);
    free(c);
}

anet_lod_coarse *anet_lod_coarse_alloc(int rows, int cols, int k, int n_fine, const int *fine_faces,
                                       anet_error *err)
{
    if (rows < 2 || cols < 2 || k < 1 || n_fine < 0) {
        anet_error_set(err, ANET_EINPUT, "lod: a coarse mesh of step %d of a %d x %d grid", k, rows,
                       cols);
        return NULL;
    }
    anet_lod_coarse *c = calloc(1, sizeof *c);
    if (c == NULL) {
        anet_error_set(err, ANET_ENOMEM, "lod: no memory for a coarse mesh");
        return NULL;
    }
    /* cells: nci x ncj, cell (ci, cj) of columns [ci k, min((ci + 1) k, cols - 1)] */
    int nci = (cols - 2) / k + 1, ncj = (rows - 2) / k + 1;
    c->k = k;
    c->rows = rows;
    c->cols = cols;
    c->n_cells = nci * ncj;
    c->n_faces = 2 * c->n_cells;
    c->n_fine = n_fine;
    c->faces = malloc(6 * (size_t)c->n_cells * sizeof *c->faces);
    c->cell_of = malloc((size_t)(n_fine > 0 ? n_fine : 1) * sizeof *c->cell_of);
    c->sums = malloc(5 * (size_t)c->n_cells * sizeof *c->sums);
    if (c->faces == NULL || c->cell_of == NULL || c->sums == NULL) {
        anet_lod_coarse_free(c);
        anet_error_set(err, ANET_ENOMEM, "lod: no memory for a coarse mesh of %d cells", nci * ncj);
        return NULL;
    }
    for (int cj = 0; cj < ncj; cj++)
        for (int ci = 0; ci < nci; ci++) {
            int c0 = ci * k, c1 = c0 + k < cols - 1 ? c0 + k : cols - 1;
            int r0 = cj * k, r1 = r0 + k < rows - 1 ? r0 + k : rows - 1;
            int cell = cj * nci + ci;
            int A = r0 * cols + c0, B = r0 * cols + c1, C = r1 * cols + c0, D = r1 * cols + c1;
            int f[6] = {A, B, D, A, D, C};
            memcpy(c->faces + 6 * (size_t)cell, f, sizeof f);
        }
    for (int t = 0; t < n_fine; t++) {
        int imin = cols, jmin = rows;
        for (int e = 0; e < 3; e++) {
            int n = fine_faces[3 * t + e];
            if (n < 0 || n >= rows * cols) {
                anet_lod_coarse_free(c);
                anet_error_set(err, ANET_EINPUT,
                               "lod: triangle %d has corner %d, outside the %d x %d grid", t, n,
                               rows, cols);
                return NULL;
            }
            imin = n % cols < imin ? n % cols : imin;
            jmin = n / cols < jmin ? n / cols : jmin;
        }
        int ci = imin / k < nci ? imin / k : nci - 1, cj = jmin / k < ncj ? jmin / k : ncj - 1;
        c->cell_of[t] = cj * nci + ci;
    }
    return c;
}

/* Twice the signed area of the triangle p, q, r of dl's nodes. */
static double area2(const anet_draw_list *dl, int p, int q, int r)
{
    return (dl->x[q] - dl->x[p]) * (dl->y[r] - dl->y[p]) -
           (dl->x[r] - dl->x[p]) * (dl->y[q] - dl->y[p]);
}

void anet_lod_coarse_colors(anet_lod_coarse *c, const anet_draw_list *dl,
                            const unsigned char *fine_rgba, unsigned char *rgba)
{
    /* per cell: the sums of w R, w G, w B with w = alpha P (the ink of a
     * fine triangle's links), of w, and of alpha |A| (the area it inks) */
    double *sum = c->sums;
    memset(sum, 0, 5 * (size_t)c->n_cells * sizeof *sum);
    const double *x = dl->x, *y = dl->y;
    for (int t = 0; t < c->n_fine; t++) {
        const unsigned char *f = fine_rgba + 4 * (size_t)t;
        const int *v = dl->faces + 3 * (size_t)t;
        double perimeter = 0.0;
        for (int e = 0; e < 3; e++) {
            int p = v[e], q = v[(e + 1) % 3];
            double dx = x[q] - x[p], dy = y[q] - y[p];
            perimeter += sqrt(dx * dx + dy * dy);
        }
        double a = f[3] / 255.0, w = a * perimeter;
        double *s = sum + 5 * (size_t)c->cell_of[t];
        for (int k = 0; k < 3; k++)
            s[k] += w * f[k];
        s[3] += w;
        s[4] += a * 0.5 * fabs(area2(dl, v[0], v[1], v[2]));
    }
    for (int cell = 0; cell < c->n_cells; cell++) {
        const double *s = sum + 5 * (size_t)cell;
        const int *v = c->faces + 6 * (size_t)cell;
        double whole =
            0.5 * (fabs(area2(dl, v[0], v[1], v[2])) + fabs(area2(dl, v[3], v[4], v[5])));
        unsigned char out[4] = {0, 0, 0, 0};
        if (s[3] > 0.0) {
            for (int k = 0; k < 3; k++)
                out[k] = (unsigned char)lround(s[k] / s[3]);
            out[3] = s[4] >= whole ? 255 : (unsigned char)lround(255.0 * s[4] / whole);
        }
        memcpy(rgba + 8 * (size_t)cell, out, 4);
        memcpy(rgba + 8 * (size_t)cell + 4, out, 4);
    }
}
