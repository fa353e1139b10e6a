#include "sim/lattice.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_rng.h>

#include "core/rng.h"

void anet_lattice_free(anet_lattice *lat)
{
    if (lat == NULL)
        return;
    free(lat->runs);
    free(lat->slot_a);
    free(lat->slot_b);
    free(lat->slot_kind);
    free(lat->slot_kept);
    free(lat->km);
    free(lat->x0);
    free(lat->y0);
    free(lat);
}

/* Appends a run of len slots joining a0+k to a0+k+off. */
static void add_run(anet_lattice *lat, int *slot, int a0, int off, int len)
{
    anet_run *r = &lat->runs[lat->n_runs++];
    r->s0 = *slot;
    r->len = len;
    r->a0 = a0;
    r->off = off;
    for (int k = 0; k < len; k++) {
        int s = *slot + k;
        lat->slot_a[s] = a0 + k;
        lat->slot_b[s] = a0 + k + off;
    }
    *slot += len;
}

anet_lattice *anet_lattice_alloc(int rows, int cols, anet_error *err)
{
    if (rows < 1 || cols < 1 || (long)rows * cols < 2 || (long)rows * cols > 100000000L) {
        anet_error_set(err, ANET_EINPUT,
                       "lattice of %d x %d nodes: need rows, cols >= 1 and "
                       "2 to 10^8 nodes",
                       rows, cols);
        return NULL;
    }
    anet_lattice *lat = calloc(1, sizeof *lat);
    if (lat == NULL)
        goto nomem;
    int n = rows * cols;
    lat->rows = rows;
    lat->cols = cols;
    lat->n_nodes = n;
    /* horizontal run (n-1 slots) + vertical run ((rows-1)*cols) + one
     * diagonal run of cols-1 slots per row pair */
    lat->n_slots = (n - 1) + (rows - 1) * cols + (rows - 1) * (cols - 1);
    int ns = lat->n_slots > 0 ? lat->n_slots : 1;
    lat->runs = calloc(2 + (rows > 1 ? rows - 1 : 0), sizeof *lat->runs);
    lat->slot_a = calloc(ns, sizeof *lat->slot_a);
    lat->slot_b = calloc(ns, sizeof *lat->slot_b);
    lat->slot_kind = calloc(ns, 1);
    lat->slot_kept = calloc(ns, 1);
    lat->km = calloc(ns, sizeof *lat->km);
    lat->x0 = calloc(n, sizeof *lat->x0);
    lat->y0 = calloc(n, sizeof *lat->y0);
    if (!lat->runs || !lat->slot_a || !lat->slot_b || !lat->slot_kind || !lat->slot_kept ||
        !lat->km || !lat->x0 || !lat->y0)
        goto nomem;

    const double h = sqrt(3.0) / 2.0;
    for (int j = 0; j < rows; j++)
        for (int i = 0; i < cols; i++) {
            lat->x0[j * cols + i] = i + 0.5 * (j % 2);
            lat->y0[j * cols + i] = j * h;
        }

    int slot = 0;
    /* horizontal: slot k joins k and k+1; real unless k is a row's last node */
    int s_h = slot;
    add_run(lat, &slot, 0, 1, n - 1);
    for (int k = 0; k < n - 1; k++)
        lat->slot_kind[s_h + k] = ((k + 1) % cols != 0) ? ANET_SLOT_HORIZONTAL : ANET_SLOT_PAD;
    if (rows > 1) {
        /* (i, j) - (i, j+1): every slot is a bond */
        int s_v = slot;
        add_run(lat, &slot, 0, cols, (rows - 1) * cols);
        for (int k = 0; k < (rows - 1) * cols; k++)
            lat->slot_kind[s_v + k] = ANET_SLOT_ROWS;
        /* even j: (i, j) - (i-1, j+1) for i >= 1: starts at node (1, j), off
         * = cols-1; odd j: (i, j) - (i+1, j+1) for i < cols-1: starts at (0, j),
         * off = cols+1. Each run has cols-1 slots, all bonds. */
        for (int j = 0; j < rows - 1; j++) {
            int s0 = slot;
            if (j % 2 == 0)
                add_run(lat, &slot, j * cols + 1, cols - 1, cols - 1);
            else
                add_run(lat, &slot, j * cols, cols + 1, cols - 1);
            for (int k = 0; k < cols - 1; k++)
                lat->slot_kind[s0 + k] = ANET_SLOT_ROWS;
        }
    }
    for (int s = 0; s < lat->n_slots; s++) {
        int real = lat->slot_kind[s] != ANET_SLOT_PAD;
        lat->slot_kept[s] = (unsigned char)real;
        lat->km[s] = real ? 1.0 : 0.0;
        lat->n_bonds_intact += real;
    }
    lat->n_bonds = lat->n_bonds_intact;
    return lat;
nomem:
    anet_lattice_free(lat);
    anet_error_set(err, ANET_ENOMEM, "lattice of %d x %d nodes: out of memory", rows, cols);
    return NULL;
}

void anet_lattice_dilute(anet_lattice *lat, double keep, uint64_t seed)
{
    if (keep >= 1.0)
        return;
    gsl_rng *r = anet_rng_alloc(seed, ANET_STREAM_DILUTION);
    for (int s = 0; s < lat->n_slots; s++) {
        if (lat->slot_kind[s] == ANET_SLOT_PAD)
            continue;
        /* one draw per intact bond, whether or not it was already removed,
         * so the set removed depends only on (seed, keep) */
        double u = r ? gsl_rng_uniform(r) : 0.0;
        if (u >= keep && lat->slot_kept[s]) {
            lat->slot_kept[s] = 0;
            lat->km[s] = 0.0;
            lat->n_bonds--;
        }
    }
    gsl_rng_free(r);
}

/* Whether nodes a and b (a < b, neighbours in the lattice) are joined by a
 * kept bond: adj holds, per node, the kept neighbours of higher index (at
 * most 3 in this lattice: right, and the two in the next row). */
static int joined(const int *adj, int a, int b)
{
    for (int k = 0; k < 3; k++)
        if (adj[3 * a + k] == b)
            return 1;
    return 0;
}

static int tri_kept(const int *adj, int p, int q, int r)
{
    int lo_pq = p < q ? p : q, hi_pq = p < q ? q : p;
    int lo_qr = q < r ? q : r, hi_qr = q < r ? r : q;
    int lo_rp = r < p ? r : p, hi_rp = r < p ? p : r;
    return joined(adj, lo_pq, hi_pq) && joined(adj, lo_qr, hi_qr) && joined(adj, lo_rp, hi_rp);
}

int anet_lattice_faces(const anet_lattice *lat, int **faces, anet_error *err)
{
    *faces = NULL;
    int rows = lat->rows, cols = lat->cols;
    size_t cap = rows > 1 && cols > 1 ? 2 * (size_t)(rows - 1) * (size_t)(cols - 1) : 0;
    if (cap == 0)
        return 0;
    int *adj = malloc(3 * (size_t)lat->n_nodes * sizeof *adj);
    int *f = malloc(3 * cap * sizeof *f);
    if (adj == NULL || f == NULL) {
        free(adj);
        free(f);
        anet_error_set(err, ANET_ENOMEM, "lattice: no memory for %zu faces", cap);
        return -1;
    }
    for (size_t k = 0; k < 3 * (size_t)lat->n_nodes; k++)
        adj[k] = -1;
    for (int s = 0; s < lat->n_slots; s++) {
        if (!lat->slot_kept[s])
            continue;
        int a = lat->slot_a[s] < lat->slot_b[s] ? lat->slot_a[s] : lat->slot_b[s];
        int b = lat->slot_a[s] < lat->slot_b[s] ? lat->slot_b[s] : lat->slot_a[s];
        for (int k = 0; k < 3; k++)
            if (adj[3 * a + k] < 0) {
                adj[3 * a + k] = b;
                break;
            }
    }
    int n = 0;
    for (int j = 0; j + 1 < rows; j++) {
        int odd = j & 1;
        for (int i = 0; i + 1 < cols; i++) {
            int p = j * cols + i, q = p + 1;       /* (i, j), (i+1, j) */
            int u = (j + 1) * cols + i, v = u + 1; /* (i, j+1), (i+1, j+1) */
            /* counter-clockwise; row j+1 is shifted by +1/2 over an even row j
             * and by -1/2 over an odd one */
            int up[3] = {p, q, odd ? v : u};
            int down[3] = {odd ? p : q, v, u};
            if (tri_kept(adj, up[0], up[1], up[2])) {
                memcpy(f + 3 * n, up, sizeof up);
                n++;
            }
            if (tri_kept(adj, down[0], down[1], down[2])) {
                memcpy(f + 3 * n, down, sizeof down);
                n++;
            }
        }
    }
    free(adj);
    if (n == 0) {
        free(f);
        return 0;
    }
    *faces = f;
    return n;
}
