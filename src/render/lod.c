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
    return k > ANET_LOD_MAX_STEP ? ANET_LOD_MAX_STEP : (int)k;
}

void anet_lod_coarse_free(anet_lod_coarse *c)
{
    if (c == NULL)
        return;
    free(c->cell_faces);
    free(c->cell_of);
    free(c->first);
    free(c->members);
    free(c->faces);
    free(c->rgba);
    free(c->folded);
    free(c->cell_rgba);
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
    c->n_fine = n_fine;
    size_t cap = (size_t)n_fine + 2 * (size_t)c->n_cells; /* grown as needed */
    c->cell_faces = malloc(6 * (size_t)c->n_cells * sizeof *c->cell_faces);
    c->cell_of = malloc((size_t)(n_fine > 0 ? n_fine : 1) * sizeof *c->cell_of);
    c->first = calloc((size_t)c->n_cells + 1, sizeof *c->first);
    c->members = malloc((size_t)(n_fine > 0 ? n_fine : 1) * sizeof *c->members);
    c->faces = malloc(3 * cap * sizeof *c->faces);
    c->rgba = malloc(4 * cap);
    c->cap = cap;
    c->folded = malloc((size_t)c->n_cells);
    c->cell_rgba = malloc(4 * (size_t)c->n_cells);
    if (c->cell_faces == NULL || c->cell_of == NULL || c->first == NULL || c->members == NULL ||
        c->faces == NULL || c->rgba == NULL || c->folded == NULL || c->cell_rgba == NULL) {
        anet_lod_coarse_free(c);
        anet_error_set(err, ANET_ENOMEM, "lod: no memory for a coarse mesh of %d cells", nci * ncj);
        return NULL;
    }
    for (int cj = 0; cj < ncj; cj++)
        for (int ci = 0; ci < nci; ci++) {
            int c0 = ci * k, c1 = c0 + k < cols - 1 ? c0 + k : cols - 1;
            int r0 = cj * k, r1 = r0 + k < rows - 1 ? r0 + k : rows - 1;
            int A = r0 * cols + c0, B = r0 * cols + c1, C = r1 * cols + c0, D = r1 * cols + c1;
            int f[6] = {A, B, D, A, D, C};
            memcpy(c->cell_faces + 6 * (size_t)(cj * nci + ci), f, sizeof f);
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
        c->first[c->cell_of[t] + 1]++;
    }
    for (int cell = 0; cell < c->n_cells; cell++)
        c->first[cell + 1] += c->first[cell];
    /* the members in order: the next place of each cell, in c->faces
     * (3 cap >= n_cells ints) until the first mesh */
    int *next = c->faces;
    memcpy(next, c->first, (size_t)c->n_cells * sizeof *next);
    for (int t = 0; t < n_fine; t++)
        c->members[next[c->cell_of[t]]++] = t;
    return c;
}

/* Twice the signed area of the triangle p, q, r of dl's nodes. */
static double area2(const anet_draw_list *dl, int p, int q, int r)
{
    return (dl->x[q] - dl->x[p]) * (dl->y[r] - dl->y[p]) -
           (dl->x[r] - dl->x[p]) * (dl->y[q] - dl->y[p]);
}

/* Room in c's mesh for more triangles: ANET_OK, or ANET_ENOMEM. */
static int mesh_room(anet_lod_coarse *c, size_t need, anet_error *err)
{
    if (need <= c->cap)
        return ANET_OK;
    size_t cap = c->cap + c->cap / 2 > need ? c->cap + c->cap / 2 : need;
    int *f = realloc(c->faces, 3 * cap * sizeof *f);
    if (f != NULL)
        c->faces = f;
    unsigned char *q = f != NULL ? realloc(c->rgba, 4 * cap) : NULL;
    if (q == NULL)
        return anet_error_set(err, ANET_ENOMEM, "lod: no memory for %zu triangles", cap);
    c->rgba = q;
    c->cap = cap;
    return ANET_OK;
}

/* The grid's node (i, j). */
static int node_at(const anet_lod_coarse *c, int i, int j)
{
    return j * c->cols + i;
}

int anet_lod_coarse_mesh(anet_lod_coarse *c, const anet_draw_list *dl,
                         const unsigned char *fine_rgba, anet_error *err)
{
    /* first every cell: whether it is folded (a triangle turned over, or
     * the fine ones' areas summing to more than the cell's), else its
     * colour from the sums of w R, w G, w B with w = alpha P (the ink of a
     * fine triangle's links), of w, and of alpha |A| (the area it inks) */
    const double *x = dl->x, *y = dl->y;
    int nci = (c->cols - 2) / c->k + 1;
    c->n_folded = 0;
    for (int cell = 0; cell < c->n_cells; cell++) {
        const int *v = c->cell_faces + 6 * (size_t)cell;
        double a1 = 0.5 * area2(dl, v[0], v[1], v[2]), a2 = 0.5 * area2(dl, v[3], v[4], v[5]);
        double s[5] = {0.0, 0.0, 0.0, 0.0, 0.0}, drawn = 0.0;
        int folded = !(a1 > 0.0 && a2 > 0.0);
        for (int m = c->first[cell]; m < c->first[cell + 1] && !folded; m++) {
            int t = c->members[m];
            const unsigned char *f = fine_rgba + 4 * (size_t)t;
            const int *u = dl->faces + 3 * (size_t)t;
            double area = 0.5 * area2(dl, u[0], u[1], u[2]);
            if (f[3] == 0)
                continue;
            if (area < 0.0) {
                folded = 1;
                break;
            }
            double perimeter = 0.0;
            for (int e = 0; e < 3; e++) {
                int p = u[e], q = u[(e + 1) % 3];
                double dx = x[q] - x[p], dy = y[q] - y[p];
                perimeter += sqrt(dx * dx + dy * dy);
            }
            double a = f[3] / 255.0, w = a * perimeter;
            for (int k = 0; k < 3; k++)
                s[k] += w * f[k];
            s[3] += w;
            s[4] += a * area;
            drawn += area;
        }
        double whole = a1 + a2;
        unsigned char *out = c->cell_rgba + 4 * (size_t)cell;
        c->folded[cell] = (unsigned char)(folded || drawn > 1.05 * whole);
        c->n_folded += c->folded[cell];
        memset(out, 0, 4);
        if (!c->folded[cell] && s[3] > 0.0) {
            for (int k = 0; k < 3; k++)
                out[k] = (unsigned char)lround(s[k] / s[3]);
            out[3] = s[4] >= whole ? 255 : (unsigned char)lround(255.0 * s[4] / whole);
        }
    }
    /* then the triangles, in cell order: a folded cell's fine ones; a cell
     * beside a folded one a fan from its middle node over its outline,
     * which takes the grid's nodes on the sides it shares with folded
     * cells (so the two meet without a gap); else its two coarse ones */
    size_t n = 0;
    for (int cell = 0; cell < c->n_cells; cell++) {
        int cnt = c->first[cell + 1] - c->first[cell];
        if (mesh_room(c, n + (size_t)(cnt > 4 * c->k + 4 ? cnt : 4 * c->k + 4), err) != ANET_OK)
            return -1;
        if (c->folded[cell]) {
            for (int m = c->first[cell]; m < c->first[cell + 1]; m++) {
                int t = c->members[m];
                memcpy(c->faces + 3 * n, dl->faces + 3 * (size_t)t, 3 * sizeof *c->faces);
                memcpy(c->rgba + 4 * n, fine_rgba + 4 * (size_t)t, 4);
                n++;
            }
            continue;
        }
        int ci = cell % nci, cj = cell / nci, ncj = c->n_cells / nci;
        int c0 = ci * c->k, c1 = c0 + c->k < c->cols - 1 ? c0 + c->k : c->cols - 1;
        int r0 = cj * c->k, r1 = r0 + c->k < c->rows - 1 ? r0 + c->k : c->rows - 1;
        /* the sides shared with folded cells: bottom, right, top, left */
        int side[4] = {cj > 0 && c->folded[cell - nci], ci + 1 < nci && c->folded[cell + 1],
                       cj + 1 < ncj && c->folded[cell + nci], ci > 0 && c->folded[cell - 1]};
        const unsigned char *col = c->cell_rgba + 4 * (size_t)cell;
        if (!(side[0] && c1 - c0 > 1) && !(side[2] && c1 - c0 > 1) && !(side[1] && r1 - r0 > 1) &&
            !(side[3] && r1 - r0 > 1)) {
            memcpy(c->faces + 3 * n, c->cell_faces + 6 * (size_t)cell, 6 * sizeof *c->faces);
            memcpy(c->rgba + 4 * n, col, 4);
            memcpy(c->rgba + 4 * n + 4, col, 4);
            n += 2;
            continue;
        }
        /* the outline counter-clockwise from (c0, r0) */
        int ring[4 * ANET_LOD_MAX_STEP + 4], nr = 0, kmax = ANET_LOD_MAX_STEP;
        for (int i = c0; i < c1; i++)
            if (i == c0 || (side[0] && i - c0 < kmax))
                ring[nr++] = node_at(c, i, r0);
        for (int j = r0; j < r1; j++)
            if (j == r0 || (side[1] && j - r0 < kmax))
                ring[nr++] = node_at(c, c1, j);
        for (int i = c1; i > c0; i--)
            if (i == c1 || (side[2] && c1 - i < kmax))
                ring[nr++] = node_at(c, i, r1);
        for (int j = r1; j > r0; j--)
            if (j == r1 || (side[3] && r1 - j < kmax))
                ring[nr++] = node_at(c, c0, j);
        int mid = node_at(c, c0 + (c1 - c0) / 2, r0 + (r1 - r0) / 2);
        for (int e = 0; e < nr; e++) {
            int tri[3] = {mid, ring[e], ring[(e + 1) % nr]};
            memcpy(c->faces + 3 * n, tri, sizeof tri);
            memcpy(c->rgba + 4 * n, col, 4);
            n++;
        }
    }
    c->n_faces = (int)n;
    return c->n_faces;
}
