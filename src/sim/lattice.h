/* Triangular lattice of rows x cols nodes with offset rows, laid out for the
 * force kernel.
 *
 * Node (i, j) (column i, row j) has index n = j*cols + i and reference
 * position x = i + (j mod 2)/2, y = j*sqrt(3)/2. Nearest neighbours (b = 1)
 * are joined by springs of stiffness K = 1:
 *   horizontal      (i, j) - (i+1, j)
 *   between rows    (i, j) - (i, j+1) for every i, and
 *                   (i, j) - (i-1, j+1) for even j, (i, j) - (i+1, j+1) for odd j.
 * An intact rows x cols sheet has rows*(cols-1) + (rows-1)*(2*cols-1) bonds.
 *
 * Layout: bonds live in "slots" grouped into runs. A run is a contiguous
 * range of slots s0..s0+len-1 in which slot s0+k joins node a0+k to node
 * a0+k+off, so the kernel reads and writes contiguous memory with no gathers
 * and no atomics. Three runs cover the sheet: all horizontal bonds as one run
 * (off = 1, with one padding slot between rows), all (i,j)-(i,j+1) bonds as
 * one run (off = cols), and the remaining between-row bonds as one run per
 * row pair (off = cols-1 from even rows, cols+1 from odd rows). Padding
 * slots, and bonds removed by dilution, have stiffness km = 0 and carry no
 * active force. Every node a run touches exists.
 */
#ifndef ANET_LATTICE_H
#define ANET_LATTICE_H

#include <stdint.h>

#include "core/error.h"

typedef enum {
    ANET_SLOT_PAD = 0,        /* not a bond of the lattice */
    ANET_SLOT_HORIZONTAL = 1, /* a -> b is the right-hand neighbour in the same row */
    ANET_SLOT_ROWS = 2        /* a in row j, b in row j+1 */
} anet_slot_kind;

typedef struct {
    int s0;  /* first slot */
    int len; /* number of slots */
    int a0;  /* node of slot s0's first end */
    int off; /* second end = first end + off */
} anet_run;

typedef struct {
    int rows, cols;
    int n_nodes;
    int n_slots;        /* slots, padding included */
    int n_bonds_intact; /* bonds of the intact sheet */
    int n_bonds;        /* bonds kept after dilution */
    int n_runs;
    anet_run *runs;
    int *slot_a, *slot_b;     /* per slot: node indices of the two ends */
    unsigned char *slot_kind; /* per slot: anet_slot_kind */
    unsigned char *slot_kept; /* per slot: 1 if a bond that survived dilution */
    double *km;               /* per slot: stiffness K (0 for padding and removed bonds) */
    double *x0, *y0;          /* per node: reference (undeformed) positions */
} anet_lattice;

/* Builds the lattice of rows x cols nodes (rows, cols >= 1, at least 2 nodes).
 * Returns NULL with err set on bad sizes (ANET_EINPUT) or no memory. */
anet_lattice *anet_lattice_alloc(int rows, int cols, anet_error *err);

/* Frees a lattice; NULL is a no-op. */
void anet_lattice_free(anet_lattice *lat);

/* Dilution: keeps each bond independently with probability keep, drawing one
 * uniform number per intact bond in slot order from a stream of `seed`.
 * Removed bonds get km = 0 and slot_kept = 0. Updates n_bonds. */
void anet_lattice_dilute(anet_lattice *lat, double keep, uint64_t seed);

/* The triangles of the sheet whose three bonds are all kept: node index
 * triples, counter-clockwise in the reference sheet, written into a
 * malloc'd array of 3 * count ints at *faces (the caller frees it; NULL
 * when there are none). Between rows j and j+1 each column pair i, i+1
 * gives an "up" triangle (two nodes in row j) and a "down" one (two in row
 * j+1); an intact rows x cols sheet has 2 (rows - 1) (cols - 1) of them,
 * tiling its reference shape. A bond removed by dilution removes the
 * triangles on either side of it, so holes in the network stay holes.
 * Returns the count, or -1 with err set (ANET_ENOMEM). */
int anet_lattice_faces(const anet_lattice *lat, int **faces, anet_error *err);

#endif
