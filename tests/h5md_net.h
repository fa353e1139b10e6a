/* The made-up network and frames the H5MD tests write (test_h5md.c,
 * h5md_writer.c; tests/h5md_check.py computes the same values): 6 nodes in
 * two rows of three, 9 bonds, 3 of them active. Every value is a short
 * binary fraction, so C and Python compute the same bits.
 *
 * Frame k of variant v (0; 1 for the frames a resumed run writes anew):
 *   step 10 k, time step dt (dt = 0.25)
 *   x[i] = i + k/4 + 1000 v,   y[i] = -i + k/2 - 1000 v
 *   sigma_mean[i] = (i + 1)(k + 1)/8 + v, sxx = sigma_mean + 1,
 *   syy = sigma_mean - 1, sxy = i/2 - k + v
 *   on[j] = (j + k + v) mod 2, n_on = their sum
 *   force = 3/2 + k + v, rg = 2 + k/2 + v, energy = -k/4 - v
 */
#ifndef ANET_TEST_H5MD_NET_H
#define ANET_TEST_H5MD_NET_H

#include <stdint.h>

#include "io/h5md.h"

#define NET_NODES  6
#define NET_BONDS  9
#define NET_ACTIVE 3
#define NET_DT     0.25

static const int net_bond_a[NET_BONDS] = {0, 1, 3, 4, 0, 1, 2, 1, 2};
static const int net_bond_b[NET_BONDS] = {1, 2, 4, 5, 3, 4, 5, 3, 4};
static const int net_active_a[NET_ACTIVE] = {1, 2, 0};
static const int net_active_b[NET_ACTIVE] = {4, 4, 1};
static const unsigned char net_node_active[NET_NODES] = {1, 1, 1, 0, 1, 0};

/* The network's description (stress: whether frames carry it). */
static inline anet_h5md_desc net_desc(int stress)
{
    anet_h5md_desc d = {
        .n_nodes = NET_NODES,
        .n_bonds = NET_BONDS,
        .bond_a = net_bond_a,
        .bond_b = net_bond_b,
        .n_active = NET_ACTIVE,
        .active_a = net_active_a,
        .active_b = net_active_b,
        .node_active = net_node_active,
        .stress = stress,
        .dt = NET_DT,
        .creator_version = "9.8.7-test",
        .scene_text = "network = { rows = 2; cols = 3; };\n",
    };
    return d;
}

/* The arrays of one frame. */
typedef struct {
    double x[NET_NODES], y[NET_NODES];
    double sigma[NET_NODES], sxx[NET_NODES], syy[NET_NODES], sxy[NET_NODES];
    unsigned char on[NET_ACTIVE];
} net_arrays;

/* Frame k of variant v, its arrays in a. */
static inline anet_h5md_frame net_frame(int k, int v, net_arrays *a)
{
    anet_h5md_frame f = {
        .step = 10 * (int64_t)k,
        .time = 10 * k * NET_DT,
        .force = 1.5 + k + v,
        .rg = 2.0 + 0.5 * k + v,
        .energy = -0.25 * k - v,
        .x = a->x,
        .y = a->y,
        .on = a->on,
        .sigma_mean = a->sigma,
        .sxx = a->sxx,
        .syy = a->syy,
        .sxy = a->sxy,
    };
    for (int i = 0; i < NET_NODES; i++) {
        a->x[i] = i + 0.25 * k + 1000.0 * v;
        a->y[i] = -i + 0.5 * k - 1000.0 * v;
        a->sigma[i] = 0.125 * (i + 1) * (k + 1) + v;
        a->sxx[i] = a->sigma[i] + 1;
        a->syy[i] = a->sigma[i] - 1;
        a->sxy[i] = 0.5 * i - k + v;
    }
    for (int j = 0; j < NET_ACTIVE; j++) {
        a->on[j] = (unsigned char)((j + k + v) % 2);
        f.n_on += a->on[j];
    }
    return f;
}

#endif
