/* Confidence intervals of a mean from a few independent samples.
 *
 * For n samples v_i: the mean m = (1/n) sum v_i, the standard deviation
 * s = sqrt( sum (v_i - m)^2 / (n - 1) ), and the 95 % two-sided interval
 * of the mean m +- t s / sqrt(n), t = t_{0.975, n-1} the quantile of
 * Student's t distribution with n - 1 degrees of freedom (the samples
 * assumed normal, as time averages over long windows are).
 */
#ifndef ANET_STATS_H
#define ANET_STATS_H

/* Degrees of freedom the t table holds: 1 .. ANET_STATS_T_MAX_DOF. */
#define ANET_STATS_T_MAX_DOF 30

/* t_{0.975, dof}, from a table (stats.c); NAN for dof outside
 * 1 .. ANET_STATS_T_MAX_DOF. */
double anet_stats_t975(int dof);

/* The mean of v[0..n-1] into *mean and the half-width of its 95 %
 * interval, t_{0.975, n-1} s / sqrt(n), into *half. n = 1: *half is NAN;
 * n < 1 or n - 1 beyond the table: both NAN. A NAN sample makes both NAN. */
void anet_stats_ci95(const double *v, int n, double *mean, double *half);

#endif
