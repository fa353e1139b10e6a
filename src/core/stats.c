#include "core/stats.h"

#include <math.h>

#include <gsl/gsl_statistics_double.h>

/* t_{0.975, dof}, the two-sided 95 % critical values of Student's t for
 * dof = 1 .. 30, as tabulated in the NIST/SEMATECH e-Handbook of
 * Statistical Methods, section 1.3.6.7.2 ("Critical values of the
 * Student's t distribution", column 0.975), to its three decimals.
 * tests/test_stats.c checks them against GSL's quantile function. */
static const double t975[ANET_STATS_T_MAX_DOF + 1] = {
    NAN,   12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306, 2.262, 2.228,
    2.201, 2.179,  2.160, 2.145, 2.131, 2.120, 2.110, 2.101, 2.093, 2.086, 2.080,
    2.074, 2.069,  2.064, 2.060, 2.056, 2.052, 2.048, 2.045, 2.042};

double anet_stats_t975(int dof)
{
    return dof >= 1 && dof <= ANET_STATS_T_MAX_DOF ? t975[dof] : NAN;
}

void anet_stats_ci95(const double *v, int n, double *mean, double *half)
{
    *mean = *half = NAN;
    if (n < 1 || n - 1 > ANET_STATS_T_MAX_DOF)
        return;
    *mean = gsl_stats_mean(v, 1, (size_t)n);
    if (n >= 2)
        *half = anet_stats_t975(n - 1) * gsl_stats_sd_m(v, 1, (size_t)n, *mean) / sqrt((double)n);
}
