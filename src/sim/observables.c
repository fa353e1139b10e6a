#include "sim/observables.h"

#include "sim/bond.h"

#include <math.h>
#include <string.h>

void anet_obs_rg(int n, const double *x, const double *y, const unsigned char *node_active,
                 double *rg, double *rg_a, double *rg_p)
{
    double cx = 0.0, cy = 0.0;
    for (int i = 0; i < n; i++) {
        cx += x[i];
        cy += y[i];
    }
    cx /= n;
    cy /= n;
    double sa = 0.0, sp = 0.0;
    int na = 0;
    for (int i = 0; i < n; i++) {
        double dx = x[i] - cx, dy = y[i] - cy, d2 = dx * dx + dy * dy;
        if (node_active != NULL && node_active[i]) {
            sa += d2;
            na++;
        } else {
            sp += d2;
        }
    }
    int np = n - na;
    if (rg)
        *rg = sqrt((sa + sp) / n);
    if (rg_a)
        *rg_a = na > 0 ? sqrt(sa / na) : 0.0;
    if (rg_p)
        *rg_p = np > 0 ? sqrt(sp / np) : 0.0;
}

double anet_obs_energy(const anet_lattice *lat, const double *x, const double *y)
{
    double e = 0.0;
    for (int s = 0; s < lat->n_slots; s++) {
        if (lat->km[s] == 0.0)
            continue;
        int a = lat->slot_a[s], b = lat->slot_b[s];
        double dx = x[b] - x[a], dy = y[b] - y[a];
        double l = sqrt(dx * dx + dy * dy) - 1.0;
        e += 0.5 * lat->km[s] * l * l;
    }
    return e;
}

void anet_obs_stress(const anet_lattice *lat, const double *x, const double *y, const double *fa,
                     double cutoff, double *sxx, double *syy, double *sxy, double *sigma_mean)
{
    int n = lat->n_nodes;
    size_t bytes = (size_t)n * sizeof(double);
    if (sxx)
        memset(sxx, 0, bytes);
    if (syy)
        memset(syy, 0, bytes);
    if (sxy)
        memset(sxy, 0, bytes);
    memset(sigma_mean, 0, bytes);
    for (int s = 0; s < lat->n_slots; s++) {
        double f = fa ? fa[s] : 0.0;
        if (lat->km[s] == 0.0 && f == 0.0)
            continue;
        int a = lat->slot_a[s], b = lat->slot_b[s];
        double dx = x[b] - x[a], dy = y[b] - y[a];
        double r2 = dx * dx + dy * dy, l = sqrt(r2);
        double il = anet_bond_il(r2, l);
        double c = lat->km[s] * (1.0 - il) + f * anet_active_q(l, il, cutoff);
        double xx = c * dx * dx, yy = c * dy * dy, xy = c * dx * dy;
        if (sxx) {
            sxx[a] += xx;
            sxx[b] += xx;
        }
        if (syy) {
            syy[a] += yy;
            syy[b] += yy;
        }
        if (sxy) {
            sxy[a] += xy;
            sxy[b] += xy;
        }
        sigma_mean[a] += 0.5 * (xx + yy);
        sigma_mean[b] += 0.5 * (xx + yy);
    }
}

static int sign(double v)
{
    return (v > 0.0) - (v < 0.0);
}

double anet_obs_dpl(const anet_lattice *lat, const double *x, const double *y)
{
    double d = 0.0;
    for (int s = 0; s < lat->n_slots; s++) {
        if (!lat->slot_kept[s])
            continue;
        int a = lat->slot_a[s], b = lat->slot_b[s];
        if (lat->slot_kind[s] == ANET_SLOT_HORIZONTAL) {
            double dx = x[b] - x[a];
            if (sign(dx) != sign(lat->x0[b] - lat->x0[a]))
                d += fabs(dx);
        } else if (lat->slot_kind[s] == ANET_SLOT_ROWS) {
            double dy = y[b] - y[a];
            if (sign(dy) != sign(lat->y0[b] - lat->y0[a]))
                d += fabs(dy);
        }
    }
    return d;
}
