/* Hessian-vector products of the frozen-state energy and its largest
 * eigenvalue by Lanczos iteration (see hessian.h).
 *
 * Per bond (slot s, ends a = slot_a[s], b = slot_b[s], d = r_b - r_a,
 * L = |d|, n = d/L, K = km[s], rest length 1) the 2x2 block is
 *   B = K n n^T + t (I - n n^T),  t = K (1 - 1/L) + fa[s]/L,
 * so B u = t u + (K - t) (n.u) n, and with u = v_b - v_a the product gets
 * -B u at node a and +B u at node b.
 *
 * with t the transverse stiffness T(L)/L and K the longitudinal one T'(L)
 * of bond.h's tension T = K (L - 1) + fa s(L):
 *   t = K (1 - 1/L) + fa q(L),   k_l = K + fa s'(L)   (s' = 0 above ls),
 * so B u = t u + (k_l - t) (n.u) n. Below the soft length the active terms
 * stay bounded (|fa q|, |fa s'| <= 3 |fa| / (2 ls)).
 *
 * Zero length. At L^2 <= ANET_BOND_TINY2 the bond has no direction; the
 * force kernel takes 1/L as 0 there, and the spring force is K d, the
 * gradient of (K/2)|d|^2 (the active force and its derivative vanish at
 * L = 0 for ls > 0). The block used is the Jacobian of that same force,
 * K I: no transverse -K/L from the spring's cone singularity at d = 0 (a set
 * of measure zero, which no smooth trajectory samples), so the product stays
 * finite and matches the dynamics actually integrated.
 *
 * Lanczos. Start vector: a fixed-seed SplitMix64 sequence, uniform in
 * [-1/2, 1/2) per component, normalised. Every Lanczos vector is kept and the
 * new one is orthogonalised against all of them (classical Gram-Schmidt, with
 * a second pass when the first removed more than 1 - 1/sqrt(2) of the norm).
 * After each step the largest eigenvalue theta of the tridiagonal matrix is
 * found by Sturm-sequence bisection (to rounding), and the last component s
 * of its unit eigenvector by the bottom-up recurrence of (theta I - T) u = 0,
 * which is a positive-pivot factorisation because theta is at or above the
 * top of every trailing submatrix's spectrum. It stops at the first of:
 *   - residual bound: |beta_{k+1} s| <= rel_tol |theta| (some eigenvalue of the
 *     operator lies within that distance of theta), or <= 1000 eps ||T||
 *     (converged to working precision, for theta near 0);
 *   - invariant subspace: beta_{k+1} <= 1000 eps ||T|| (theta is then exact);
 *   - min(max_iter, 2 n_nodes) steps (max_iter <= 0 means 2 n_nodes).
 * The change of theta between steps is not used as a test: it understates
 * the error when convergence is slow. On the 50 x 50 sheet at rest the top
 * two eigenvalues differ by only 8e-9 relative; the Ritz value first settles
 * between them, changing by less than 1e-14 per step for tens of steps while
 * the residual stays near 1e-8, and reaches the top one only after ~390
 * steps. Stopping on a change below 1e-10 returned a value 1e-9 too low
 * after 200 steps; the residual bound at 1e-10 does not stop until the
 * pair is resolved.
 * Storage grows as needed, up to 2 n_nodes doubles per step taken.
 */
#include "sim/hessian.h"

#include "sim/bond.h"

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

/* Rest length b of every bond (docs/model.md: b = 1). */
#define REST_LENGTH 1.0

/* Seed of the start vector: fixed, so the result is deterministic. */
#define START_SEED 0x616e65742d686573ULL

/* The bond's block: transverse t and longitudinal k_l (see the top); 0 if
 * it has no direction (then the block is K I). */
static int bond_block(double k, double fa, double dx, double dy, double ls, double *nx, double *ny,
                      double *t, double *kl)
{
    const double r2 = dx * dx + dy * dy;
    if (!(r2 > ANET_BOND_TINY2))
        return 0;
    const double len = sqrt(r2), il = 1.0 / len;
    *t = k * (1.0 - REST_LENGTH * il) + fa * anet_active_q(len, il, ls);
    *kl = k + fa * anet_active_ds(len, ls);
    *nx = dx * il;
    *ny = dy * il;
    return 1;
}

void anet_hessian_apply(const anet_lattice *lat, const double *x, const double *y, const double *fa,
                        double cutoff, const double *v, double *out)
{
    const size_t n2 = 2 * (size_t)lat->n_nodes;
    memset(out, 0, n2 * sizeof *out);
    for (int s = 0; s < lat->n_slots; s++) {
        const double k = lat->km[s];
        if (k == 0.0)
            continue; /* padding or removed bond */
        const size_t a = (size_t)lat->slot_a[s], b = (size_t)lat->slot_b[s];
        const double ux = v[2 * b] - v[2 * a], uy = v[2 * b + 1] - v[2 * a + 1];
        double nx, ny, t, kl, hx = k * ux, hy = k * uy;
        if (bond_block(k, fa ? fa[s] : 0.0, x[b] - x[a], y[b] - y[a], cutoff, &nx, &ny, &t, &kl)) {
            const double c = (kl - t) * (nx * ux + ny * uy);
            hx = t * ux + c * nx;
            hy = t * uy + c * ny;
        }
        out[2 * a] -= hx;
        out[2 * a + 1] -= hy;
        out[2 * b] += hx;
        out[2 * b + 1] += hy;
    }
}

double anet_hessian_gershgorin(const anet_lattice *lat, const double *x, const double *y,
                               const double *fa, double cutoff, double *work)
{
    memset(work, 0, (size_t)lat->n_nodes * sizeof *work);
    for (int s = 0; s < lat->n_slots; s++) {
        const double k = lat->km[s];
        if (k == 0.0)
            continue;
        const int a = lat->slot_a[s], b = lat->slot_b[s];
        double nx, ny, t, kl, top = fmax(k, 0.0);
        if (bond_block(k, fa ? fa[s] : 0.0, x[b] - x[a], y[b] - y[a], cutoff, &nx, &ny, &t, &kl))
            top = fmax(fmax(kl, t), 0.0);
        work[a] += top;
        work[b] += top;
    }
    double m = 0.0;
    for (int i = 0; i < lat->n_nodes; i++)
        m = fmax(m, work[i]);
    return 2.0 * m;
}

static double dot(const double *u, const double *v, size_t n)
{
    double s0 = 0.0, s1 = 0.0, s2 = 0.0, s3 = 0.0;
    size_t i = 0;
    for (; i + 4 <= n; i += 4) {
        s0 += u[i] * v[i];
        s1 += u[i + 1] * v[i + 1];
        s2 += u[i + 2] * v[i + 2];
        s3 += u[i + 3] * v[i + 3];
    }
    for (; i < n; i++)
        s0 += u[i] * v[i];
    return (s0 + s1) + (s2 + s3);
}

static void axpy(double a, const double *x, double *y, size_t n)
{
    for (size_t i = 0; i < n; i++)
        y[i] += a * x[i];
}

static uint64_t splitmix_next(uint64_t *state)
{
    uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

/* Number of eigenvalues below xs of the k x k symmetric tridiagonal matrix
 * with diagonal al[0..k-1] and off-diagonal be[1..k-1] (be[i] couples i-1, i). */
static int sturm_below(const double *al, const double *be, int k, double xs, double pivmin)
{
    int count = 0;
    double d = al[0] - xs;
    for (int i = 0;;) {
        if (fabs(d) < pivmin)
            d = -pivmin;
        if (d < 0.0)
            count++;
        if (++i == k)
            break;
        d = al[i] - xs - be[i] * be[i] / d;
    }
    return count;
}

/* Largest eigenvalue of the tridiagonal matrix above (lo_hint: a value known
 * to be at or below it, or -INFINITY) and, in *last, the modulus of the last
 * component of its unit eigenvector. */
static double tridiag_top(const double *al, const double *be, int k, double lo_hint, double *last)
{
    double lo = INFINITY, hi = -INFINITY, bmax2 = 0.0;
    for (int i = 0; i < k; i++) {
        const double r = (i > 0 ? fabs(be[i]) : 0.0) + (i + 1 < k ? fabs(be[i + 1]) : 0.0);
        lo = fmin(lo, al[i] - r);
        hi = fmax(hi, al[i] + r);
        if (i > 0)
            bmax2 = fmax(bmax2, be[i] * be[i]);
    }
    const double pivmin = DBL_MIN / DBL_EPSILON * fmax(1.0, bmax2);
    const double margin = 2.0 * DBL_EPSILON * fmax(fabs(lo), fabs(hi)) + pivmin;
    lo -= margin;
    hi += margin;
    if (lo_hint > lo && lo_hint < hi && sturm_below(al, be, k, lo_hint, pivmin) < k)
        lo = lo_hint;
    for (int it = 0; it < 4096; it++) {
        const double mid = lo + 0.5 * (hi - lo);
        if (mid <= lo || mid >= hi || hi - lo <= 2.0 * DBL_EPSILON * fmax(fabs(lo), fabs(hi)))
            break;
        if (sturm_below(al, be, k, mid, pivmin) == k)
            hi = mid;
        else
            lo = mid;
    }
    const double theta = hi; /* all eigenvalues are below hi */

    /* (theta I - T) u = 0 from the bottom row up, u[k-1] = 1: pivots
     * p_i = theta - al[i] - be[i+1]^2 / p_{i+1} >= 0, u[i-1] = p_i u[i] / be[i]. */
    double u = 1.0, sumsq = 1.0, scale = 1.0, p = 0.0;
    for (int i = k - 1; i >= 1; i--) {
        p = theta - al[i] - (i + 1 < k ? be[i + 1] * be[i + 1] / p : 0.0);
        if (p < pivmin)
            p = pivmin;
        u = p * u / be[i];
        sumsq += u * u;
        if (u > 1e150) {
            u *= 1e-150;
            sumsq *= 1e-300;
            scale *= 1e-150;
        }
    }
    *last = scale / sqrt(sumsq);
    return theta;
}

int anet_hessian_lambda_max(const anet_lattice *lat, const double *x, const double *y,
                            const double *fa, double cutoff, int max_iter, double rel_tol,
                            double *lambda)
{
    const size_t n = 2 * (size_t)lat->n_nodes;
    int status = ANET_ENOMEM;
    int m = max_iter;
    if (m <= 0 || (size_t)m > n)
        m = (int)n;

    /* the three vectors of the recurrence: q_{k-1}, q_k, and w */
    double *qp = NULL, *qk = NULL, *w = NULL, *al = NULL, *be = NULL;
    qp = calloc(n, sizeof *qp);
    qk = malloc(n * sizeof *qk);
    w = malloc(n * sizeof *w);
    al = malloc((size_t)m * sizeof *al);
    be = malloc(((size_t)m + 1) * sizeof *be);
    if (qp == NULL || qk == NULL || w == NULL || al == NULL || be == NULL)
        goto fail;

    uint64_t seed = START_SEED;
    double nrm2 = 0.0;
    for (size_t i = 0; i < n; i++) {
        qk[i] = (double)(splitmix_next(&seed) >> 11) * 0x1.0p-53 - 0.5;
        nrm2 += qk[i] * qk[i];
    }
    const double inv = 1.0 / sqrt(nrm2);
    for (size_t i = 0; i < n; i++)
        qk[i] *= inv;

    be[0] = 0.0;
    double theta = 0.0, tnorm = 0.0;
    for (int k = 0; k < m; k++) {
        anet_hessian_apply(lat, x, y, fa, cutoff, qk, w);
        const double a = dot(qk, w, n);
        axpy(-a, qk, w, n);
        if (k > 0)
            axpy(-be[k], qp, w, n);
        const double bnext = sqrt(dot(w, w, n));
        al[k] = a;
        tnorm = fmax(tnorm, fabs(a) + be[k] + bnext);

        double last;
        theta = tridiag_top(al, be, k + 1, k > 0 ? theta : -INFINITY, &last);
        const double resid = bnext * last;
        if (resid <= rel_tol * fabs(theta) || resid <= 1000.0 * DBL_EPSILON * tnorm)
            break;
        if (bnext <= 1000.0 * DBL_EPSILON * tnorm || k + 1 == m)
            break;

        /* q_{k+1} = w / beta into qp (q_{k-1} is no longer needed) */
        const double ib = 1.0 / bnext;
        for (size_t i = 0; i < n; i++)
            qp[i] = w[i] * ib;
        double *t = qp;
        qp = qk;
        qk = t;
        be[k + 1] = bnext;
    }
    *lambda = theta;
    status = ANET_OK;

fail:
    free(qp);
    free(qk);
    free(w);
    free(al);
    free(be);
    return status;
}
