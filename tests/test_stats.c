/* The 95 % confidence interval of a mean (core/stats.h): the t table
 * against GSL's quantile function, intervals of small data sets computed
 * by hand, and the coverage of the interval on normal samples. */
#include "testutil.h"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "core/stats.h"

static void t_table_matches_the_quantile_function(void **state)
{
    (void)state;
    for (int dof = 1; dof <= ANET_STATS_T_MAX_DOF; dof++)
        /* the table has three decimals */
        assert_close(anet_stats_t975(dof), gsl_cdf_tdist_Pinv(0.975, dof), 5.0001e-4);
    assert_true(isnan(anet_stats_t975(0)));
    assert_true(isnan(anet_stats_t975(ANET_STATS_T_MAX_DOF + 1)));
}

static void intervals_by_hand(void **state)
{
    (void)state;
    double m, h;
    /* 1..5: mean 3, s^2 = (4 + 1 + 0 + 1 + 4) / 4 = 2.5, t_4 = 2.776:
     * h = 2.776 sqrt(2.5 / 5) = 2.776 / sqrt(2) = 1.962928 */
    const double a[] = {1, 2, 3, 4, 5};
    anet_stats_ci95(a, 5, &m, &h);
    assert_close(m, 3.0, 1e-15);
    assert_close(h, 1.962928, 1e-6);
    /* two samples 2, 4: s = sqrt(2), h = t_1 s / sqrt(2) = 12.706 */
    const double b[] = {2, 4};
    anet_stats_ci95(b, 2, &m, &h);
    assert_close(m, 3.0, 1e-15);
    assert_close(h, 12.706, 1e-12);
    /* paired differences of (10.1, 10.4, 9.8) and (10.0, 10.35, 9.7):
     * d = (0.1, 0.05, 0.1), mean 1/12, s^2 = (1/3600 + 4/3600 + 1/3600) / 2
     * = 1/1200, h = 4.303 sqrt(1/1200 / 3) = 4.303 / 60 = 0.0717167 */
    const double x[] = {10.1, 10.4, 9.8}, y[] = {10.0, 10.35, 9.7};
    double d[3];
    for (int i = 0; i < 3; i++)
        d[i] = x[i] - y[i];
    anet_stats_ci95(d, 3, &m, &h);
    assert_close(m, 1.0 / 12.0, 1e-14);
    assert_close(h, 4.303 / 60.0, 1e-12);
    /* equal samples: no spread; one sample: no interval; a NAN: none */
    const double c[] = {7, 7, 7, 7};
    anet_stats_ci95(c, 4, &m, &h);
    assert_close(m, 7.0, 0.0);
    assert_close(h, 0.0, 0.0);
    anet_stats_ci95(c, 1, &m, &h);
    assert_close(m, 7.0, 0.0);
    assert_true(isnan(h));
    const double e[] = {1, NAN, 3};
    anet_stats_ci95(e, 3, &m, &h);
    assert_true(isnan(m) && isnan(h));
    double big[ANET_STATS_T_MAX_DOF + 2] = {0};
    anet_stats_ci95(big, ANET_STATS_T_MAX_DOF + 2, &m, &h);
    assert_true(isnan(m) && isnan(h));
}

/* Of 20000 intervals from 5 normal samples, 95 % hold the true mean:
 * binomial sd sqrt(0.95 0.05 / 20000) = 0.0015, so within 0.006. */
static void coverage_on_normal_samples(void **state)
{
    (void)state;
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(r, 12345);
    const int trials = 20000;
    int hit = 0;
    for (int k = 0; k < trials; k++) {
        double v[5], m, h;
        for (int i = 0; i < 5; i++)
            v[i] = 2.0 + 0.3 * gsl_ran_gaussian(r, 1.0);
        anet_stats_ci95(v, 5, &m, &h);
        hit += fabs(m - 2.0) <= h;
    }
    gsl_rng_free(r);
    double cover = (double)hit / trials;
    assert_close(cover, 0.95, 0.006);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(t_table_matches_the_quantile_function),
        cmocka_unit_test(intervals_by_hand),
        cmocka_unit_test(coverage_on_normal_samples),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
