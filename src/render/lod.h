/* The links' level of detail (docs/rendering.md "Level of detail"): where a
 * sheet's links are about a pixel long on screen, the link quads cover the
 * flat sheet solidly and drawing millions of them shows nothing that its
 * triangles, drawn flat, do not. This module gives each triangle of a draw
 * list the colour its links would leave on it, for anet_draw_list's
 * face_rgba:
 *
 *   colour  the mean of its three links' category colours (8-bit values,
 *           as the renderer blends; unweighted: at these scales a link's
 *           ink is mostly its round caps, w wide whatever its length);
 *   alpha   the mean coverage its links' lines of width w would give it,
 *           from its inradius on screen (anet_lod_coverage): 1 on a flat
 *           sheet below the threshold, less where the sheet is stretched;
 *
 * and the renderer darkens the pixels where such triangles overlap, the
 * sheet folded over itself (face_overlap_shade = ANET_LOD_OVERLAP_SHADE a
 * layer). It knows nothing of the simulation: the links and triangles are
 * the draw list's.
 */
#ifndef ANET_LOD_H
#define ANET_LOD_H

#include <stddef.h>

#include "core/error.h"
#include "render/render.h"

/* The darkening of each layer beyond the first where coloured triangles
 * overlap (anet_draw_list.face_overlap_shade): two layers 0.75 of the
 * colour, three 0.56, four or more 0.42. */
#define ANET_LOD_OVERLAP_SHADE 0.25

/* The view scale (pixels per world unit, the lattice's b) at or below which
 * the links of width w pixels (0: the renderer's 2) cover a flat triangular
 * sheet solidly: the triangle's inradius s / (2 sqrt 3) is at most w/2 -
 * 1/2, where a line's coverage is still 1, so s <= sqrt(3) (w - 1); kept
 * within [1, 2] (at most a pixel or two a link). 1.732 for w = 2. */
double anet_lod_threshold(double link_width);

/* The mean coverage of a triangle of inradius r pixels by lines of width w
 * pixels (0: 2) drawn on its edges, as the renderer draws them (a linear
 * edge ramp a pixel wide; under 1 pixel, 1 pixel wide with opacity w): the
 * larger of the nearest edge's mean coverage over the triangle (exact for
 * one line at a time: the points at least t from every edge are a similar
 * triangle of inradius r - t) and 1 - exp(-ink), ink = 2 h o / r the
 * lines' ink per area (h the drawn half width, o the opacity), which holds
 * where many lines overlap. In [0, 1]; 1 for r <= 0. */
double anet_lod_coverage(double inradius, double link_width);

/* For each of the n_faces triangles (3 node indices each), the link of the
 * draw list's (a[l], b[l]) on each of its edges (corner 0-1, 1-2, 2-0), or
 * -1 where there is none: into a malloc'd array of 3 n_faces ints at *out
 * (the caller frees it; NULL when n_faces is 0). ANET_OK, ANET_EINPUT for a
 * node outside [0, n_nodes), or ANET_ENOMEM, with err set. */
int anet_lod_face_links(int n_nodes, int n_links, const int *a, const int *b, int n_faces,
                        const int *faces, int **out, anet_error *err);

/* The colours of dl's n_faces triangles into rgba (4 bytes a triangle), for
 * the links' categories (dl->category) in desc's colours and link width, at
 * px_per_b pixels per world unit (the view's scale, render.c's s):
 * face_links as anet_lod_face_links made them. A triangle with k < 3 links
 * has the mean of their colours and k/3 of the coverage; none, alpha 0. */
void anet_lod_face_colors(const anet_draw_list *dl, const int *face_links,
                          const anet_render_desc *desc, double px_per_b, unsigned char *rgba);

/* Where a sheet's triangles are themselves far under a pixel, a coarser
 * mesh draws the same picture with fewer of them (the renderer's cost is
 * per triangle): the step k = floor(threshold / s) (anet_lod_threshold of
 * link_width, s = px_per_b), at least 1, so that its triangles too are at
 * most the threshold on screen: 1 down to 0.87 pixels per b at the
 * default width, 2 for the 1000 x 1000 sheet at 1280 x 720 (0.746); at
 * most ANET_LOD_MAX_STEP. */
int anet_lod_step(double px_per_b, double link_width);
#define ANET_LOD_MAX_STEP 64 /* the largest step (a sheet 40000 nodes wide in 1280 pixels) */

/* The coarse mesh of step k of a sheet whose nodes form a rows x cols grid,
 * node (i, j) (column i, row j) of index j cols + i (sim/lattice.h's
 * numbering), its fine triangles counter-clockwise in the unfolded sheet
 * (anet_lattice_faces): cells of the grid's nodes every k columns and rows
 * (and the last column and row), the cell of columns [c0, c1] and rows
 * [r0, r1] two triangles, (c0, r0) (c1, r0) (c1, r1) and (c0, r0) (c1, r1)
 * (c0, r1), their corners nodes of the fine grid (the draw list keeps its
 * nodes). Each fine triangle belongs to the cell of its lowest column and
 * row. Where the sheet folds within a cell, the coarse triangles cannot show
 * it (the fine ones reach beyond them): such a cell is drawn by its fine
 * triangles (anet_lod_coarse_mesh). */
typedef struct {
    int k, rows, cols;
    int n_cells;
    int n_fine;
    int *cell_faces; /* 6 node indices a cell: its two coarse triangles */
    int *cell_of;    /* per fine triangle: its cell */
    int *first;      /* per cell: its fine triangles are members[first[c] .. first[c + 1] - 1] */
    int *members;
    /* the mesh anet_lod_coarse_mesh made last */
    int n_faces;
    int *faces;                        /* 3 node indices a triangle */
    unsigned char *rgba;               /* 4 bytes a triangle */
    size_t cap;                        /* triangles faces and rgba have room for */
    int n_folded;                      /* cells drawn by their fine triangles */
    unsigned char *folded, *cell_rgba; /* per cell: folded; its colour */
} anet_lod_coarse;

/* NULL with err set (ANET_EINPUT for a grid of fewer than 2 rows or
 * columns, k < 1 or a fine corner outside the grid; ANET_ENOMEM). */
anet_lod_coarse *anet_lod_coarse_alloc(int rows, int cols, int k, int n_fine, const int *fine_faces,
                                       anet_error *err);
void anet_lod_coarse_free(anet_lod_coarse *c);

/* The mesh to draw for dl (its nodes the grid's, its faces the fine
 * triangles) with the fine triangles' colours fine_rgba (as
 * anet_lod_face_colors made them) into c->faces, c->rgba, c->n_faces
 * (returned; -1 with err set, ANET_ENOMEM), in cell order. A cell is drawn
 * by its fine triangles when one of them or of its coarse ones is turned
 * over (signed area of the other sign: folded) or their areas sum to more
 * than 1.05 times the cell's (overlapping); else in one colour: the mean of
 * its fine triangles' colours weighted by their alpha times their
 * perimeter (their links' length: a contracted triangle's links count for
 * less, between the links' count and its area, which show its colour too
 * much and too little against the links drawn one by one:
 * docs/rendering.md), and as alpha the area they cover (alpha |A| summed)
 * over the cell's, at most 1 (a cell with holes covers less, as its fine
 * triangles did); by its two coarse triangles, or where it borders a
 * folded cell by a fan from its middle node over its outline through the
 * grid's nodes on the sides it shares with folded cells, so that the two
 * meet without a gap (a straight coarse edge beside fine ones would leave
 * slivers). */
int anet_lod_coarse_mesh(anet_lod_coarse *c, const anet_draw_list *dl,
                         const unsigned char *fine_rgba, anet_error *err);

#endif
