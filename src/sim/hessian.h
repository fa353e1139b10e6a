/* Stiffness of the frozen-state energy and the stability limits it implies.
 *
 * With ON/OFF states frozen the dynamics is the gradient flow of
 *   E = H + sum over active links of w_l f |r_i - r_j|,
 *   H = (K/2) sum over bonds of (|r_i - r_j| - b)^2.
 * For a bond with unit vector n and length L, the 2x2 block of the Hessian
 * of E is
 *   K n n^T + (K (1 - b/L) + w f / L) (I - n n^T),
 * entering as +block on (i,i), (j,j) and -block on (i,j), (j,i). The active
 * term adds a transverse stiffness w f / L. lambda_max is its largest
 * eigenvalue, found by Lanczos iteration on Hessian-vector products (no matrix
 * is formed). Explicit methods on the linearised flow dr/dt = -A r are
 * stable for dt <= c / lambda_max with c = 2 (Euler, Heun), about 2.785 (RK4).
 */
#ifndef ANET_HESSIAN_H
#define ANET_HESSIAN_H

#include "sim/lattice.h"

/* out = Hessian(E) at (x, y) applied to v, where v and out are
 * interleaved (vx0, vy0, vx1, vy1, ...) of length 2*n_nodes (out must not
 * be v). fa holds the per-slot active force w f (NULL: springs only), cutoff
 * the soft length of the active force (bond.h). A bond of zero length gets
 * the block K I: the derivative of the force K d the kernel uses there. */
void anet_hessian_apply(const anet_lattice *lat, const double *x, const double *y, const double *fa,
                        double cutoff, const double *v, double *out);

/* Largest eigenvalue of the Hessian at (x, y), by Lanczos iteration started
 * from a fixed pseudo-random vector (deterministic), up to max_iter steps
 * (max_iter <= 0: 2 n_nodes); it stops when the residual bound
 * |beta_k s_k| <= rel_tol |lambda| (the top two eigenvalues of a large sheet
 * are 1e-8 apart, so the change of the estimate is no test). Without
 * reorthogonalisation: only the top Ritz value is wanted, and the loss of
 * orthogonality in floating point makes copies of the values that have
 * converged, which neither move it nor spoil its residual bound (Paige's
 * analysis of the Lanczos process). Full reorthogonalisation, which this
 * replaced, gave the same values to 12 digits in the same number of steps
 * at a cost growing as steps^2 (`anet info` on the 50 x 50 sheet: 0.33 s,
 * now 0.14 s; docs/benchmarks.md). Memory: 3 vectors of 2 n_nodes doubles
 * and 2 max_iter doubles. Returns ANET_OK and *lambda (the best estimate if
 * max_iter was reached), or ANET_ENOMEM. */
int anet_hessian_lambda_max(const anet_lattice *lat, const double *x, const double *y,
                            const double *fa, double cutoff, int max_iter, double rel_tol,
                            double *lambda);

/* An upper bound on lambda_max at (x, y). Each bond's block B has the
 * eigenvalues k_l (longitudinal) and t (transverse; hessian.c), and the
 * Hessian is the sum over bonds of A^T B A with A = (e_b - e_a) x I; replacing
 * each B by its positive part B+ (negative eigenvalues set to 0) can only
 * raise the top eigenvalue, and the block Gershgorin theorem bounds that of
 * the sum by max over nodes of 2 * sum over its bonds of max(k_l, t, 0).
 * Negative curvature (a compressed spring's transverse -K/L near zero
 * length) thus does not inflate the bound; explicit methods are limited by
 * the top of the spectrum only. One pass over the bonds (about the cost of a
 * force evaluation), no iteration, never below the true value: about twice
 * it on the flat sheet (12 K against 6 K for a node with six bonds).
 * work: n_nodes doubles. */
double anet_hessian_gershgorin(const anet_lattice *lat, const double *x, const double *y,
                               const double *fa, double cutoff, double *work);

/* Stability constants: dt_max = c / lambda_max on the negative real axis. */
#define ANET_STABILITY_EULER 2.0
#define ANET_STABILITY_HEUN  2.0
#define ANET_STABILITY_RK4   2.785293563405282

#endif
