/* The force law of one bond, shared by the force kernels' reference loop,
 * the Hessian, the stress, the frozen-state energy and the tests.
 *
 * A bond of length L between a and b (d = r_b - r_a, u = d/L) with spring
 * stiffness K (rest length b = 1) and active force fa (w f this step) pulls
 * its first end with the tension
 *   T(L) = K (L - 1) + fa s(L),
 * F_a += T u, F_b -= T u. The study's dipole has s = 1: constant magnitude
 * along the bond, undefined at L = 0 and of stiffness fa/L, unbounded as an
 * active bond with f > K b is pulled through zero length. Below the soft
 * length ls (activity.cutoff) the magnitude is switched off smoothly with
 * the smoothstep of x = L/ls:
 *   s(L) = 3 x^2 - 2 x^3   (L < ls),   1 (L >= ls),
 * which has s(0) = 0, s(ls) = 1 and s'(0) = s'(ls) = 0: the force and its
 * Jacobian are continuous, the active force vanishes at L = 0 with its
 * derivative, and the active stiffness is bounded by 3 |fa| / (2 ls).
 * ls = 0 keeps the study's law (s = 1 for every L > 0).
 *
 * In kernel form the force on a is c d with
 *   c = K (1 - 1/L) + fa q(L),   q = s(L)/L = (3 x - 2 x^2)/ls below ls,
 * 1/L above; q needs no division below ls. The potential of the active
 * part (its gradient is the force) is fa v(L) with
 *   v(L) = ls (x^3 - x^4/2)  (L < ls),   L - ls/2  (L >= ls),
 * continuous at ls. At L^2 <= ANET_BOND_TINY2 (L = 0 in practice) 1/L is
 * taken as 0: the spring force is then K d, finite and continuous.
 */
#ifndef ANET_BOND_H
#define ANET_BOND_H

/* L^2 at or below which a bond has no direction. */
#define ANET_BOND_TINY2 1e-200

/* 1/L, or 0 where L^2 <= ANET_BOND_TINY2. */
static inline double anet_bond_il(double r2, double len)
{
    return r2 > ANET_BOND_TINY2 ? 1.0 / len : 0.0;
}

/* s(L): the fraction of fa the bond carries. */
static inline double anet_active_s(double len, double ls)
{
    if (len >= ls)
        return 1.0;
    double x = len / ls;
    return x * x * (3.0 - 2.0 * x);
}

/* q(L) = s(L)/L (il = 1/L from anet_bond_il). */
static inline double anet_active_q(double len, double il, double ls)
{
    if (len >= ls)
        return il;
    double x = len / ls;
    return x * (3.0 - 2.0 * x) / ls;
}

/* s'(L): the longitudinal active stiffness per unit fa. */
static inline double anet_active_ds(double len, double ls)
{
    if (len >= ls)
        return 0.0;
    double x = len / ls;
    return 6.0 * x * (1.0 - x) / ls;
}

/* v(L): the active potential per unit fa. */
static inline double anet_active_v(double len, double ls)
{
    if (len >= ls)
        return len - 0.5 * ls;
    double x = len / ls;
    return ls * x * x * x * (1.0 - 0.5 * x);
}

#endif
