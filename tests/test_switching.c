/* Statistical tests of the switching of active links (src/sim/switching.c).
 *
 * The telegraph implementation draws geometric dwell lengths instead of one
 * random number per link per step. These tests check that the resulting
 * chain has exactly the statistics of the study's per-step law (docs/model.md,
 * "Switching (telegraph process)"): per step dt an OFF link stays OFF with
 * probability (1-P) + P e^{-dt/tau}, an ON link stays ON with probability
 * P + (1-P) e^{-dt/tau}, and at step 0 each link is ON with probability P.
 *
 * Every expected value below is computed here from those two stay
 * probabilities (exact formulas, an exact dynamic programme, or an
 * independent per-step reference simulation driven by GSL's MT19937), never
 * from numbers the implementation reports. All seeds are fixed, so the test
 * is deterministic; the thresholds (p > 1e-4 for chi-square tests, |z| < 5
 * for means) are ones a correct implementation passes robustly.
 *
 * Laws: P in {0.5, 0.3, 0.8} x tau in {1, 3} x dt in {0.01, 0.1}. At
 * dt = 0.1 the discrete law differs measurably from its continuum limit, so
 * those cases show that the chain is the exact discrete law.
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>
#include <cmocka.h>

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "sim/switching.h"

#define P_MIN 1e-4 /* smallest accepted chi-square p-value */
#define Z_MAX 5.0  /* largest accepted |z| of a mean */

/* Added to every seed; rebuild with -DANET_TEST_SEED_OFFSET=k to repeat the
 * whole program on other (still fixed) samples. */
#ifndef ANET_TEST_SEED_OFFSET
#define ANET_TEST_SEED_OFFSET 0
#endif

typedef struct {
    double p_on, tau, dt;
} law;

static const law LAWS[] = {
    {0.5, 1.0, 0.01}, {0.5, 3.0, 0.01}, {0.3, 1.0, 0.01}, {0.3, 3.0, 0.01},
    {0.8, 1.0, 0.01}, {0.8, 3.0, 0.01}, {0.5, 1.0, 0.1},  {0.5, 3.0, 0.1},
    {0.3, 1.0, 0.1},  {0.3, 3.0, 0.1},  {0.8, 1.0, 0.1},  {0.8, 3.0, 0.1},
};
#define N_LAWS ((int)(sizeof LAWS / sizeof LAWS[0]))

/* ---- the law, from docs/model.md's stay probabilities -------------------- */

static double stay_prob(const law *L, int state)
{
    double e = exp(-L->dt / L->tau);
    return state ? L->p_on + (1.0 - L->p_on) * e : (1.0 - L->p_on) + L->p_on * e;
}

/* Per-step probability of leaving `state`. */
static double leave_prob(const law *L, int state)
{
    return 1.0 - stay_prob(L, state);
}

/* Lag-one correlation of the chain: 1 - q_on - q_off. */
static double rho(const law *L)
{
    return 1.0 - leave_prob(L, 0) - leave_prob(L, 1);
}

/* Variance of the ON fraction averaged over n independent stationary links
 * and steps 0..S-1: P(1-P)/(n S^2) sum_{i,j} rho^|i-j|. */
static double var_on_fraction(double p, double r, long S, long n)
{
    double s = (double)S;
    double pair_sum =
        s * (1.0 + r) / (1.0 - r) - 2.0 * r * (1.0 - pow(r, s)) / ((1.0 - r) * (1.0 - r));
    return p * (1.0 - p) * pair_sum / (s * s * (double)n);
}

static anet_switching *new_sw(anet_switching_kind kind, int n, double p, double tau, double dt,
                              uint64_t seed)
{
    anet_switching_desc d = {.kind = kind,
                             .n_links = n,
                             .p_on = p,
                             .tau = tau,
                             .dt = dt,
                             .seed = seed + ANET_TEST_SEED_OFFSET};
    anet_switching *sw = anet_switching_alloc(&d);
    assert_non_null(sw);
    return sw;
}

/* The kind the statistical tests below run: the study's telegraph, or the
 * events process, which sampled on the grid has the same law (switching.h). */
static anet_switching_kind g_kind = ANET_SWITCH_TELEGRAPH;

static anet_switching *new_telegraph(const law *L, int n, uint64_t seed)
{
    return new_sw(g_kind, n, L->p_on, L->tau, L->dt, seed);
}

static void *xcalloc(size_t n, size_t size)
{
    void *p = calloc(n > 0 ? n : 1, size);
    assert_non_null(p);
    return p;
}

/* ---- chi-square machinery ------------------------------------------- */

/* Groups the values 0..len-1 (pmf p, which sums to 1) into consecutive bins
 * of probability >= pmin each; bin b holds values lo[b]..lo[b+1]-1. Returns
 * the number of bins; lo must hold len+1 entries. */
static int make_bins(const double *p, int len, double pmin, int *lo)
{
    int nb = 0;
    double acc = 0.0;
    lo[0] = 0;
    for (int i = 0; i < len; i++) {
        acc += p[i];
        if (acc >= pmin) {
            lo[++nb] = i + 1;
            acc = 0.0;
        }
    }
    if (nb == 0)
        nb = 1;
    lo[nb] = len; /* a short remainder joins the last bin */
    return nb;
}

static double bin_sum_d(const double *x, const int *lo, int b)
{
    double s = 0.0;
    for (int i = lo[b]; i < lo[b + 1]; i++)
        s += x[i];
    return s;
}

static double bin_sum_l(const long *x, const int *lo, int b)
{
    double s = 0.0;
    for (int i = lo[b]; i < lo[b + 1]; i++)
        s += (double)x[i];
    return s;
}

static long total_l(const long *x, int len)
{
    long s = 0;
    for (int i = 0; i < len; i++)
        s += x[i];
    return s;
}

/* Goodness of fit of the histogram obs[0..len-1] to the pmf p (bins of
 * probability >= max(1/50, 20/N)). Returns the p-value; *nbins if not NULL. */
static double chisq_gof(const double *p, const long *obs, int len, int *nbins)
{
    long n = total_l(obs, len);
    int *lo = xcalloc((size_t)len + 1, sizeof *lo);
    int nb = make_bins(p, len, fmax(1.0 / 50.0, 20.0 / (double)n), lo);
    double chi2 = 0.0;
    for (int b = 0; b < nb; b++) {
        double e = (double)n * bin_sum_d(p, lo, b), o = bin_sum_l(obs, lo, b);
        chi2 += (o - e) * (o - e) / e;
    }
    free(lo);
    if (nbins != NULL)
        *nbins = nb;
    return gsl_cdf_chisq_Q(chi2, nb - 1);
}

/* Expected chi-square excess (noncentrality) of a GOF test against the pmf
 * `alt` with N samples drawn from `truth`, on the bins chisq_gof uses. */
static double noncentrality(const double *truth, const double *alt, int len, long n)
{
    int *lo = xcalloc((size_t)len + 1, sizeof *lo);
    int nb = make_bins(alt, len, fmax(1.0 / 50.0, 20.0 / (double)n), lo);
    double lam = 0.0;
    for (int b = 0; b < nb; b++) {
        double pa = bin_sum_d(alt, lo, b), pt = bin_sum_d(truth, lo, b);
        lam += (double)n * (pt - pa) * (pt - pa) / pa;
    }
    free(lo);
    return lam;
}

/* Two-sample chi-square test that histograms a and b come from the same
 * law; bins are fixed in advance from the pmf p. Returns the p-value. */
static double chisq_two_sample(const long *a, const long *b, const double *p, int len)
{
    long na = total_l(a, len), nbt = total_l(b, len);
    int *lo = xcalloc((size_t)len + 1, sizeof *lo);
    int nb = make_bins(p, len, fmax(1.0 / 50.0, 20.0 / (double)(na < nbt ? na : nbt)), lo);
    double ka = sqrt((double)nbt / (double)na), kb = sqrt((double)na / (double)nbt);
    double chi2 = 0.0;
    int used = 0;
    for (int i = 0; i < nb; i++) {
        double r = bin_sum_l(a, lo, i), s = bin_sum_l(b, lo, i);
        if (r + s > 0.0) {
            chi2 += (ka * r - kb * s) * (ka * r - kb * s) / (r + s);
            used++;
        }
    }
    free(lo);
    return gsl_cdf_chisq_Q(chi2, used - 1);
}

/* ---- dwell-time collection ------------------------------------------ */

/* Geometric pmf of a dwell in steps, Pr(k) = (1-q)^{k-1} q for k >= 1, on
 * 0..kmax with the tail Pr(k > kmax) in slot kmax+1. */
static void geometric_pmf(double q, int kmax, double *p)
{
    double l1q = log1p(-q);
    p[0] = 0.0;
    for (int k = 1; k <= kmax; k++)
        p[k] = q * exp((double)(k - 1) * l1q);
    p[kmax + 1] = exp((double)kmax * l1q);
}

typedef struct {
    int kmax[2];   /* [0] OFF, [1] ON */
    long *hist[2]; /* hist[s][k] for dwell k = 1..kmax steps, [kmax+1]: longer */
    long n[2];
    double sum[2]; /* sum of dwell lengths in steps (exact in double) */
} dwells;

static void dwells_init(dwells *d, const law *L)
{
    memset(d, 0, sizeof *d);
    for (int s = 0; s < 2; s++) {
        /* Pr(k > kmax) ~ 1e-4: far beyond the last chi-square bin */
        d->kmax[s] = (int)ceil(log(1e-4) / log1p(-leave_prob(L, s)));
        d->hist[s] = xcalloc((size_t)d->kmax[s] + 2, sizeof(long));
    }
}

static void dwells_free(dwells *d)
{
    free(d->hist[0]);
    free(d->hist[1]);
}

static void dwells_add(dwells *d, int state, int64_t k)
{
    assert_true(k >= 1);
    d->n[state]++;
    d->sum[state] += (double)k;
    d->hist[state][k > d->kmax[state] ? d->kmax[state] + 1 : k]++;
}

/* Runs the implementation on n links until step >= S and every link has
 * completed m dwells after its first switch. Records those m complete dwells
 * per link (a fixed number per link, so no window bias) and returns the ON
 * fraction averaged over steps 0..S-1 and all links. */
static double collect_impl(const law *L, int n, int m, long S, uint64_t seed, dwells *d)
{
    anet_switching *sw = new_telegraph(L, n, seed);
    int *changed = xcalloc((size_t)n, sizeof *changed);
    int64_t *last = xcalloc((size_t)n, sizeof *last);
    int *count = xcalloc((size_t)n, sizeof *count);
    for (int k = 0; k < n; k++)
        last[k] = -1;
    const unsigned char *on = anet_switching_states(sw);
    double on_sum = anet_switching_count_on(sw);
    int done = 0;
    while (done < n || anet_switching_step(sw) < S) {
        int nc = anet_switching_advance(sw, changed);
        int64_t step = anet_switching_step(sw);
        for (int i = 0; i < nc; i++) {
            int k = changed[i];
            if (last[k] >= 0 && count[k] < m) {
                dwells_add(d, !on[k], step - last[k]);
                if (++count[k] == m)
                    done++;
            }
            last[k] = step;
        }
        if (step < S)
            on_sum += anet_switching_count_on(sw);
    }
    free(count);
    free(last);
    free(changed);
    anet_switching_free(sw);
    return on_sum / ((double)n * (double)S);
}

/* The independent reference: the study's law verbatim, one uniform number
 * per link per step (GSL MT19937), same protocol as collect_impl. */
static double collect_naive(const law *L, int n, int m, long S, gsl_rng *r, dwells *d)
{
    double stay[2] = {stay_prob(L, 0), stay_prob(L, 1)};
    double on_sum = 0.0;
    for (int k = 0; k < n; k++) {
        int s = gsl_rng_uniform(r) < L->p_on;
        long last = -1;
        int count = 0;
        for (long t = 0; t < S || count < m; t++) {
            if (t < S)
                on_sum += s;
            if (gsl_rng_uniform(r) >= stay[s]) { /* switch between t and t+1 */
                if (last >= 0 && count < m) {
                    dwells_add(d, s, t + 1 - last);
                    count++;
                }
                last = t + 1;
                s = !s;
            }
        }
    }
    return on_sum / ((double)n * (double)S);
}

static const char *state_name(int s)
{
    return s ? "ON " : "OFF";
}

/* ---- 1. stationary ON fraction -------------------------------------- */

static void test_on_fraction(void **unused)
{
    (void)unused;
    const int n = 2000;
    for (int li = 0; li < N_LAWS; li++) {
        const law *L = &LAWS[li];
        long S = lround(500.0 * L->tau / L->dt); /* 500 tau per link */
        anet_switching *sw = new_telegraph(L, n, 1000 + (uint64_t)li);
        int *changed = xcalloc((size_t)n, sizeof *changed);
        double sd_binom = sqrt((double)n * L->p_on * (1.0 - L->p_on));
        double z0 = (anet_switching_count_on(sw) - n * L->p_on) / sd_binom;
        double on_sum = anet_switching_count_on(sw);
        while (anet_switching_step(sw) < S - 1) {
            anet_switching_advance(sw, changed);
            on_sum += anet_switching_count_on(sw);
        }
        double z_end = (anet_switching_count_on(sw) - n * L->p_on) / sd_binom;
        double frac = on_sum / ((double)n * (double)S);
        double se = sqrt(var_on_fraction(L->p_on, rho(L), S, n));
        double z = (frac - L->p_on) / se;
        printf("  [on-fraction] P=%.1f tau=%.0f dt=%.2f: time average %.5f (se %.5f) z=%+.2f;"
               " step 0 z=%+.2f, step %ld z=%+.2f\n",
               L->p_on, L->tau, L->dt, frac, se, z, z0, S - 1, z_end);
        assert_true(fabs(z) < Z_MAX);
        assert_true(fabs(z0) < Z_MAX);
        assert_true(fabs(z_end) < Z_MAX);
        free(changed);
        anet_switching_free(sw);
    }
}

/* ---- 2. dwell times -------------------------------------------------- */

static void test_dwell_times(void **unused)
{
    (void)unused;
    const int n = 4000, m = 50;
    for (int li = 0; li < N_LAWS; li++) {
        const law *L = &LAWS[li];
        dwells d;
        dwells_init(&d, L);
        collect_impl(L, n, m, 1, 2000 + (uint64_t)li, &d);
        for (int s = 0; s < 2; s++) {
            double q = leave_prob(L, s);
            int len = d.kmax[s] + 2;
            double *p = xcalloc((size_t)len, sizeof *p);
            double *p_cont = xcalloc((size_t)len, sizeof *p_cont);
            geometric_pmf(q, d.kmax[s], p);
            int nb;
            double pval = chisq_gof(p, d.hist[s], len, &nb);

            /* means in time units: exact discrete dt/q; continuum tau/(1-P), tau/P */
            double mean = L->dt * d.sum[s] / (double)d.n[s];
            double mean_exact = L->dt / q;
            double mean_cont = L->tau / (s ? 1.0 - L->p_on : L->p_on);
            double se = L->dt * sqrt((1.0 - q) / (double)d.n[s]) / q;
            double z = (mean - mean_exact) / se, z_cont = (mean - mean_cont) / se;

            /* the continuum law sampled on the step grid: exponential dwell
             * with rate 1/mean_cont rounded up to whole steps, i.e. geometric
             * with q' = 1 - exp(-dt/mean_cont) != q */
            geometric_pmf(-expm1(-L->dt / mean_cont), d.kmax[s], p_cont);
            double pval_cont = chisq_gof(p_cont, d.hist[s], len, NULL);
            double lam_cont = noncentrality(p, p_cont, len, d.n[s]);

            printf(
                "  [dwell] P=%.1f tau=%.0f dt=%.2f %s: N=%ld q=%.6f, chi2 p=%.3g (%d bins);"
                " mean %.4f vs dt/q %.4f z=%+.2f; continuum %.4f z=%+.1f, geometric(q') p=%.2g\n",
                L->p_on, L->tau, L->dt, state_name(s), d.n[s], q, pval, nb, mean, mean_exact, z,
                mean_cont, z_cont, pval_cont);
            assert_true(d.n[s] > 50000);
            assert_true(pval > P_MIN);
            assert_true(fabs(z) < Z_MAX);
            if (L->dt <= 0.01)
                assert_true(fabs(mean_exact - mean_cont) < 0.01 * mean_cont);
            /* where the discrete and continuum laws are well separated for
             * this sample size, the data must reject the continuum one */
            if (fabs(mean_exact - mean_cont) / se > 10.0)
                assert_true(fabs(z_cont) > Z_MAX);
            if (lam_cont > 200.0)
                assert_true(pval_cont < P_MIN);
            free(p_cont);
            free(p);
        }
        dwells_free(&d);
    }
}

/* ---- 3. autocorrelation --------------------------------------------- */

static void test_autocorrelation(void **unused)
{
    (void)unused;
    const int n = 100000;
    for (int li = 0; li < N_LAWS; li++) {
        const law *L = &LAWS[li];
        const double p = L->p_on;
        /* lags: one step, and 0.1, 0.5, 1, 2 tau */
        long lags[5] = {1, lround(0.1 * L->tau / L->dt), lround(0.5 * L->tau / L->dt),
                        lround(L->tau / L->dt), lround(2.0 * L->tau / L->dt)};
        anet_switching *sw = new_telegraph(L, n, 3000 + (uint64_t)li);
        int *changed = xcalloc((size_t)n, sizeof *changed);
        unsigned char *s0 = xcalloc((size_t)n, 1);
        memcpy(s0, anet_switching_states(sw), (size_t)n);
        for (int j = 0; j < 5; j++) {
            if (j > 0 && lags[j] == lags[j - 1])
                continue;
            while (anet_switching_step(sw) < lags[j])
                anet_switching_advance(sw, changed);
            const unsigned char *sm = anet_switching_states(sw);
            long tab[4] = {0, 0, 0, 0}; /* index 2*s0 + sm */
            long cross = 0;             /* pairs (2i, 2i+1): s_0 of one link, s_m of the next */
            double cross_sum = 0.0;
            for (int k = 0; k < n; k++)
                tab[2 * s0[k] + sm[k]]++;
            for (int k = 0; k + 1 < n; k += 2) {
                cross_sum += (s0[k] - p) * (sm[k + 1] - p);
                cross++;
            }
            /* exact joint law of (s_0, s_m) for the stationary chain */
            double c = pow(rho(L), (double)lags[j]);
            double pj[4] = {(1.0 - p) * (1.0 - p + p * c), (1.0 - p) * p * (1.0 - c),
                            p * (1.0 - p) * (1.0 - c), p * (p + (1.0 - p) * c)};
            assert_true(fabs(c - exp(-(double)lags[j] * L->dt / L->tau)) < 1e-12);
            double ex = 0.0, ex2 = 0.0, est = 0.0;
            for (int a = 0; a < 2; a++)
                for (int b = 0; b < 2; b++) {
                    double x = (a - p) * (b - p);
                    ex += pj[2 * a + b] * x;
                    ex2 += pj[2 * a + b] * x * x;
                    est += (double)tab[2 * a + b] * x;
                }
            double v = p * (1.0 - p);
            double c_hat = est / (double)n / v;
            double se = sqrt((ex2 - ex * ex) / (double)n) / v;
            double z = (c_hat - c) / se;
            double chi2 = 0.0;
            for (int i = 0; i < 4; i++) {
                double e = (double)n * pj[i];
                chi2 += ((double)tab[i] - e) * ((double)tab[i] - e) / e;
            }
            double pval = gsl_cdf_chisq_Q(chi2, 3);
            /* different links are independent: cross-correlation zero */
            double z_cross = cross_sum / v / sqrt((double)cross);
            printf("  [autocorr] P=%.1f tau=%.0f dt=%.2f m=%4ld: C=%.5f exact %.5f z=%+.2f,"
                   " joint chi2 p=%.3g; cross-link z=%+.2f\n",
                   p, L->tau, L->dt, lags[j], c_hat, c, z, pval, z_cross);
            assert_true(fabs(z) < Z_MAX);
            assert_true(pval > P_MIN);
            assert_true(fabs(z_cross) < Z_MAX);
        }
        free(s0);
        free(changed);
        anet_switching_free(sw);
    }
}

/* ---- 4. switch counts in a window ----------------------------------- */

/* Exact pmf of the number of switches in W steps of one link started in the
 * stationary law, by dynamic programming over (state, count); pmf[0..cmax],
 * pmf[cmax+1] = Pr(count > cmax). */
static void count_pmf(const law *L, long W, int cmax, double *pmf)
{
    size_t len = (size_t)cmax + 2;
    double *f[2] = {xcalloc(len, sizeof(double)), xcalloc(len, sizeof(double))};
    double *g[2] = {xcalloc(len, sizeof(double)), xcalloc(len, sizeof(double))};
    double stay[2] = {stay_prob(L, 0), stay_prob(L, 1)};
    f[0][0] = 1.0 - L->p_on;
    f[1][0] = L->p_on;
    for (long t = 0; t < W; t++) {
        int top = t < cmax + 1 ? (int)t : cmax + 1;
        for (int s = 0; s < 2; s++)
            memset(g[s], 0, len * sizeof(double));
        for (int c = 0; c <= top; c++) {
            int c1 = c < cmax + 1 ? c + 1 : cmax + 1;
            for (int s = 0; s < 2; s++) {
                g[s][c] += f[s][c] * stay[s];
                g[!s][c1] += f[s][c] * (1.0 - stay[s]);
            }
        }
        for (int s = 0; s < 2; s++) {
            double *tmp = f[s];
            f[s] = g[s];
            g[s] = tmp;
        }
    }
    for (size_t c = 0; c < len; c++)
        pmf[c] = f[0][c] + f[1][c];
    for (int s = 0; s < 2; s++) {
        free(f[s]);
        free(g[s]);
    }
}

typedef struct {
    double mean, var, mu3, mu4;
} moments;

static moments pmf_moments(const double *p, int len)
{
    moments mo = {0, 0, 0, 0};
    for (int c = 0; c < len; c++)
        mo.mean += c * p[c];
    for (int c = 0; c < len; c++) {
        double x = c - mo.mean;
        mo.var += p[c] * x * x;
        mo.mu3 += p[c] * x * x * x;
        mo.mu4 += p[c] * x * x * x * x;
    }
    return mo;
}

static void test_switch_counts(void **unused)
{
    (void)unused;
    const int n = 100000, cmax = 200;
    for (int li = 0; li < N_LAWS; li++) {
        const law *L = &LAWS[li];
        long W = lround(20.0 * L->tau / L->dt); /* window of 20 tau */
        double *pmf = xcalloc((size_t)cmax + 2, sizeof *pmf);
        count_pmf(L, W, cmax, pmf);
        assert_true(pmf[cmax + 1] < 1e-12);
        moments mo = pmf_moments(pmf, cmax + 1);

        anet_switching *sw = new_telegraph(L, n, 4000 + (uint64_t)li);
        int *changed = xcalloc((size_t)n, sizeof *changed);
        int *count = xcalloc((size_t)n, sizeof *count);
        while (anet_switching_step(sw) < W) {
            int nc = anet_switching_advance(sw, changed);
            for (int i = 0; i < nc; i++)
                count[changed[i]]++;
        }
        long *hist = xcalloc((size_t)cmax + 2, sizeof *hist);
        double sum = 0.0, sum2 = 0.0;
        for (int k = 0; k < n; k++) {
            hist[count[k] > cmax ? cmax + 1 : count[k]]++;
            sum += count[k];
        }
        double xbar = sum / n;
        for (int k = 0; k < n; k++)
            sum2 += (count[k] - xbar) * (count[k] - xbar);
        double s2 = sum2 / (n - 1);
        int nb;
        double pval = chisq_gof(pmf, hist, cmax + 2, &nb);

        /* s^2 - xbar against its exact expectation var - mean; the variance
         * of the statistic to leading order in 1/n from the exact moments */
        double se_diff = sqrt((mo.mu4 - mo.var * mo.var + mo.var - 2.0 * mo.mu3) / n);
        double diff = s2 - xbar, diff_exact = mo.var - mo.mean;
        double z_diff = (diff - diff_exact) / se_diff;
        double z_mean = (xbar - mo.mean) / sqrt(mo.var / n);
        /* index of dispersion s^2/xbar, delta-method error */
        double m1 = mo.mean, v = mo.var;
        double se_d = sqrt(((mo.mu4 - v * v) / (m1 * m1) + v * v * v / (m1 * m1 * m1 * m1) -
                            2.0 * v * mo.mu3 / (m1 * m1 * m1)) /
                           n);
        double disp = s2 / xbar;
        printf("  [counts] P=%.1f tau=%.0f dt=%.2f W=%ld: mean %.4f (exact %.4f, z=%+.2f),"
               " chi2 p=%.3g (%d bins); var-mean %.4f exact %.4f (se %.4f, z=%+.2f);"
               " dispersion %.4f exact %.4f (se %.4f)\n",
               L->p_on, L->tau, L->dt, W, xbar, mo.mean, z_mean, pval, nb, diff, diff_exact,
               se_diff, z_diff, disp, v / m1, se_d);
        assert_true(pval > P_MIN);
        assert_true(fabs(z_mean) < Z_MAX);
        assert_true(fabs(z_diff) < Z_MAX);
        assert_true(fabs(disp - v / m1) < Z_MAX * se_d);

        if (L->p_on == 0.5) {
            /* each step switches with probability q whatever the state:
             * Binomial(W, q); check the DP against GSL's binomial pmf, and
             * the data against the binomial directly */
            double q = leave_prob(L, 1);
            double *pb = xcalloc((size_t)cmax + 2, sizeof *pb);
            double max_dev = 0.0, below = 0.0;
            for (int c = 0; c <= cmax; c++) {
                pb[c] = gsl_ran_binomial_pdf((unsigned)c, q, (unsigned)W);
                below += pb[c];
                max_dev = fmax(max_dev, fabs(pb[c] - pmf[c]));
            }
            pb[cmax + 1] = fmax(0.0, 1.0 - below);
            assert_true(max_dev < 1e-10); /* DP round-off over W steps */
            double pval_b = chisq_gof(pb, hist, cmax + 2, NULL);
            /* Poisson, the continuum limit */
            double *pp = xcalloc((size_t)cmax + 2, sizeof *pp);
            below = 0.0;
            for (int c = 0; c <= cmax; c++) {
                pp[c] = gsl_ran_poisson_pdf((unsigned)c, W * q);
                below += pp[c];
            }
            pp[cmax + 1] = fmax(0.0, 1.0 - below);
            double pval_p = chisq_gof(pp, hist, cmax + 2, NULL);
            double lam_p = noncentrality(pb, pp, cmax + 2, n);
            double z_poisson = (disp - 1.0) / se_d;
            printf("           binomial(W=%ld, q=%.5f) chi2 p=%.3g, DP-binomial max dev %.1e;"
                   " Poisson chi2 p=%.3g (noncentrality %.1f), dispersion-1 z=%+.2f\n",
                   W, q, pval_b, max_dev, pval_p, lam_p, z_poisson);
            assert_true(pval_b > P_MIN);
            /* dispersion 1 - q: Poisson-like where q is below the resolution,
             * measurably binomial where it is not */
            if (q < 2.0 * se_d)
                assert_true(fabs(z_poisson) < Z_MAX);
            if (q / se_d > 10.0)
                assert_true(z_poisson < -Z_MAX);
            if (lam_p < 5.0)
                assert_true(pval_p > P_MIN);
            free(pp);
            free(pb);
        } else {
            /* not Poisson: the DP's var - mean is resolved by this sample,
             * and the data show it with the DP's sign */
            assert_true(fabs(diff_exact) > 10.0 * se_diff);
            assert_true(diff * (diff_exact > 0 ? 1.0 : -1.0) > Z_MAX * se_diff);
        }
        free(hist);
        free(count);
        free(changed);
        anet_switching_free(sw);
        free(pmf);
    }
}

/* ---- 5. equivalence with the per-step law ---------------------------- */

static void test_naive_equivalence(void **unused)
{
    (void)unused;
    static const law cases[] = {{0.5, 3.0, 0.01}, {0.3, 1.0, 0.01}, {0.8, 1.0, 0.1}};
    const int n = 1000, m = 100;
    gsl_rng *r = gsl_rng_alloc(gsl_rng_mt19937);
    assert_non_null(r);
    gsl_rng_set(r, 20240601UL + ANET_TEST_SEED_OFFSET);
    for (int ci = 0; ci < 3; ci++) {
        const law *L = &cases[ci];
        long S = lround(200.0 * L->tau / L->dt);
        dwells di, dn;
        dwells_init(&di, L);
        dwells_init(&dn, L);
        double f_impl = collect_impl(L, n, m, S, 5000 + (uint64_t)ci, &di);
        double f_naive = collect_naive(L, n, m, S, r, &dn);
        double var = var_on_fraction(L->p_on, rho(L), S, n);
        double z_f = (f_impl - f_naive) / sqrt(2.0 * var);
        double z_naive = (f_naive - L->p_on) / sqrt(var);
        printf("  [naive] P=%.1f tau=%.0f dt=%.2f: ON fraction geometric %.5f per-step %.5f"
               " (two-sample z=%+.2f; per-step vs P z=%+.2f)\n",
               L->p_on, L->tau, L->dt, f_impl, f_naive, z_f, z_naive);
        assert_true(fabs(z_f) < Z_MAX);
        assert_true(fabs(z_naive) < Z_MAX);
        for (int s = 0; s < 2; s++) {
            int len = di.kmax[s] + 2;
            double *p = xcalloc((size_t)len, sizeof *p);
            geometric_pmf(leave_prob(L, s), di.kmax[s], p);
            double p2 = chisq_two_sample(di.hist[s], dn.hist[s], p, len);
            double p_ref = chisq_gof(p, dn.hist[s], len, NULL);
            double mi = di.sum[s] / (double)di.n[s], mn = dn.sum[s] / (double)dn.n[s];
            double q = leave_prob(L, s);
            double sd = sqrt(1.0 - q) / q;
            double z_m = (mi - mn) / (sd * sqrt(1.0 / (double)di.n[s] + 1.0 / (double)dn.n[s]));
            printf("          %s dwell: N %ld / %ld, two-sample chi2 p=%.3g, mean steps %.2f /"
                   " %.2f (z=%+.2f); per-step reference vs geometric pmf p=%.3g\n",
                   state_name(s), di.n[s], dn.n[s], p2, mi, mn, z_m, p_ref);
            assert_true(p2 > P_MIN);
            assert_true(p_ref > P_MIN);
            assert_true(fabs(z_m) < Z_MAX);
            free(p);
        }
        dwells_free(&di);
        dwells_free(&dn);
    }
    gsl_rng_free(r);
}

/* ---- 6. mean-field, frozen, next_event, degenerate P ----------------- */

static void test_mean_field(void **unused)
{
    (void)unused;
    const int n = 1000;
    const double p = 0.3;
    anet_switching *sw = new_sw(ANET_SWITCH_MEAN_FIELD, n, p, 1.0, 0.01, 7);
    int *changed = xcalloc((size_t)n, sizeof *changed);
    for (int t = 0; t < 2000; t++) {
        assert_int_equal(anet_switching_step(sw), t);
        const unsigned char *on = anet_switching_states(sw);
        for (int k = 0; k < n; k++) {
            assert_int_equal(on[k], 1);
            assert_true(anet_switching_weight(sw, k) == p);
        }
        assert_int_equal(anet_switching_count_on(sw), n);
        assert_true(anet_switching_next_event(sw) == INT64_MAX);
        assert_int_equal(anet_switching_advance(sw, changed), 0);
    }
    free(changed);
    anet_switching_free(sw);
}

static void test_frozen(void **unused)
{
    (void)unused;
    const int n = 100000;
    const double ps[3] = {0.5, 0.3, 0.8};
    int *changed = xcalloc((size_t)n, sizeof *changed);
    unsigned char *s0 = xcalloc((size_t)n, 1);
    for (int i = 0; i < 3; i++) {
        anet_switching *sw = new_sw(ANET_SWITCH_FROZEN, n, ps[i], 1.0, 0.1, 70 + (uint64_t)i);
        const unsigned char *on = anet_switching_states(sw);
        memcpy(s0, on, (size_t)n);
        long n_on = 0;
        for (int k = 0; k < n; k++)
            n_on += s0[k];
        double z = (n_on - n * ps[i]) / sqrt(n * ps[i] * (1.0 - ps[i]));
        printf("  [frozen] P=%.1f: ON fraction %.5f z=%+.2f\n", ps[i], (double)n_on / n, z);
        assert_true(fabs(z) < Z_MAX);
        assert_int_equal(anet_switching_count_on(sw), n_on);
        for (int t = 1; t <= 5000; t++) {
            assert_true(anet_switching_next_event(sw) == INT64_MAX);
            assert_int_equal(anet_switching_advance(sw, changed), 0);
            assert_int_equal(anet_switching_step(sw), t);
            if (t % 500 == 0) {
                assert_memory_equal(on, s0, (size_t)n);
                assert_int_equal(anet_switching_count_on(sw), n_on);
                for (int k = 0; k < n; k++)
                    assert_true(anet_switching_weight(sw, k) == (double)s0[k]);
            }
        }
        anet_switching_free(sw);
    }
    free(s0);
    free(changed);
}

/* next_event announces exactly the steps at which advance reports changes,
 * and advance reports exactly the links whose state flipped. */
static void test_next_event(void **unused)
{
    (void)unused;
    const int n = 40;
    const law L = {0.3, 1.0, 0.1};
    anet_switching *sw = new_telegraph(&L, n, 99);
    int *changed = xcalloc((size_t)n, sizeof *changed);
    unsigned char prev[40], seen[40];
    long events = 0, quiet = 0;
    for (int t = 0; t < 20000; t++) {
        int64_t next = anet_switching_next_event(sw);
        assert_true(next > anet_switching_step(sw));
        memcpy(prev, anet_switching_states(sw), (size_t)n);
        int nc = anet_switching_advance(sw, changed);
        int64_t step = anet_switching_step(sw);
        assert_int_equal(step, t + 1);
        const unsigned char *on = anet_switching_states(sw);
        if (step < next) {
            assert_int_equal(nc, 0);
            quiet++;
        } else {
            assert_int_equal(step, next);
            assert_true(nc > 0);
            events++;
        }
        memset(seen, 0, sizeof seen);
        for (int i = 0; i < nc; i++) {
            assert_true(changed[i] >= 0 && changed[i] < n);
            assert_int_equal(seen[changed[i]], 0);
            seen[changed[i]] = 1;
        }
        int n_on = 0;
        for (int k = 0; k < n; k++) {
            assert_int_equal(on[k] != prev[k], seen[k]);
            assert_true(anet_switching_weight(sw, k) == (double)on[k]);
            n_on += on[k];
        }
        assert_int_equal(anet_switching_count_on(sw), n_on);
    }
    printf("  [next_event] %ld steps with switches, %ld quiet steps\n", events, quiet);
    assert_true(events > 1000 && quiet > 1000);
    free(changed);
    anet_switching_free(sw);
}

/* P = 0 and P = 1: every link stays OFF (ON) for ever. */
static void test_degenerate_p(void **unused)
{
    (void)unused;
    const int n = 1000;
    int *changed = xcalloc((size_t)n, sizeof *changed);
    for (int on_state = 0; on_state < 2; on_state++) {
        anet_switching *sw =
            new_sw(ANET_SWITCH_TELEGRAPH, n, (double)on_state, 1.0, 0.1, 5 + (uint64_t)on_state);
        for (int t = 0; t < 10000; t++) {
            assert_int_equal(anet_switching_count_on(sw), on_state * n);
            assert_true(anet_switching_next_event(sw) == INT64_MAX);
            assert_int_equal(anet_switching_advance(sw, changed), 0);
        }
        const unsigned char *on = anet_switching_states(sw);
        for (int k = 0; k < n; k++)
            assert_int_equal(on[k], on_state);
        anet_switching_free(sw);
    }
    free(changed);
}

/* ---- 7. determinism -------------------------------------------------- */

/* Runs `steps` steps and returns a hash of the state sequence of the first
 * `n_keep` links (FNV-1a); the sequence itself goes to seq if not NULL. */
static uint64_t run_sequence(const law *L, int n, int n_keep, uint64_t seed, int steps,
                             unsigned char *seq)
{
    anet_switching *sw = new_telegraph(L, n, seed);
    int *changed = xcalloc((size_t)n, sizeof *changed);
    uint64_t h = 1469598103934665603ULL;
    for (int t = 0; t <= steps; t++) {
        const unsigned char *on = anet_switching_states(sw);
        for (int k = 0; k < n_keep; k++) {
            h = (h ^ on[k]) * 1099511628211ULL;
            if (seq != NULL)
                seq[(size_t)t * (size_t)n_keep + (size_t)k] = on[k];
        }
        if (t < steps)
            anet_switching_advance(sw, changed);
    }
    free(changed);
    anet_switching_free(sw);
    return h;
}

static void test_determinism(void **unused)
{
    (void)unused;
    const law L = {0.5, 1.0, 0.1};
    const int n = 100, steps = 5000;
    size_t len = (size_t)(steps + 1) * n;
    unsigned char *a = xcalloc(len, 1), *b = xcalloc(len, 1);
    run_sequence(&L, n, n, 12345, steps, a);
    run_sequence(&L, n, n, 12345, steps, b);
    assert_memory_equal(a, b, len);
    run_sequence(&L, n, n, 12346, steps, b);
    size_t agree = 0;
    for (size_t i = 0; i < len; i++)
        agree += a[i] == b[i];
    /* independent sequences agree with probability P^2 + (1-P)^2 = 1/2 */
    printf("  [determinism] seeds 12345/12346 agree on %.4f of (link, step) states\n",
           (double)agree / (double)len);
    assert_true(agree < len);
    assert_true(fabs((double)agree / (double)len - 0.5) < 0.05);
    free(a);
    free(b);
}

static void test_stream_per_link(void **unused)
{
    (void)unused;
    const law L = {0.3, 1.0, 0.1};
    const int steps = 20000, keep = 10;
    size_t len = (size_t)(steps + 1) * keep;
    unsigned char *a = xcalloc(len, 1), *b = xcalloc(len, 1);
    run_sequence(&L, 10, keep, 777, steps, a);
    run_sequence(&L, 1000, keep, 777, steps, b);
    assert_memory_equal(a, b, len);
    size_t flips = 0;
    for (size_t i = keep; i < len; i++)
        flips += a[i] != a[i - keep];
    printf("  [streams] first %d links identical with n_links = 10 and 1000 over %d steps"
           " (%zu switches)\n",
           keep, steps, flips);
    assert_true(flips > 1000);
    free(a);
    free(b);
}

/* ---- events: one realisation for every dt ---------------------------- */

/* The events process sampled on grids of dt = 0.05, 0.01 and 0.002: at
 * every time the grids share (multiples of 0.05) the states are the same,
 * link by link, and so is each link's next switching time: the realisation
 * does not depend on dt. */
static void test_events_same_realisation(void **unused)
{
    (void)unused;
    const int n = 400;
    const double dts[3] = {0.05, 0.01, 0.002};
    anet_switching *sw[3];
    int *changed = xcalloc((size_t)n, sizeof *changed);
    for (int g = 0; g < 3; g++)
        sw[g] = new_sw(ANET_SWITCH_EVENTS, n, 0.3, 2.0, dts[g], 77);
    long switches = 0;
    for (int m = 0; m <= 2000; m++) { /* t = 0.05 m up to 100 */
        for (int g = 0; g < 3; g++) {
            int64_t target = lround(m * 0.05 / dts[g]);
            while (anet_switching_step(sw[g]) < target)
                switches += g == 2 ? anet_switching_advance(sw[g], changed)
                                   : (anet_switching_advance(sw[g], changed), 0);
        }
        for (int g = 1; g < 3; g++) {
            assert_memory_equal(anet_switching_states(sw[0]), anet_switching_states(sw[g]),
                                (size_t)n);
            for (int k = 0; k < n; k++)
                assert_true(anet_switching_next_time(sw[0], k) ==
                            anet_switching_next_time(sw[g], k));
        }
    }
    printf("  [events] 400 links to t = 100: the same states at 2001 common times on three "
           "grids; %ld changes of state on the finest\n",
           switches);
    /* expected changes of state: about n t 2 P (1 - P) / tau on a fine grid */
    assert_true(fabs(switches - 400 * 100.0 * 2 * 0.3 * 0.7 / 2.0) < 0.1 * 400 * 100.0 * 0.21);
    for (int g = 0; g < 3; g++)
        anet_switching_free(sw[g]);
    free(changed);
}

/* The events process sampled on the grid passes the telegraph law's own
 * tests: ON fraction, dwell times (geometric in steps, with the telegraph's
 * q), autocorrelation and switch counts. */
static void test_events_law(void **unused)
{
    g_kind = ANET_SWITCH_EVENTS;
    test_on_fraction(unused);
    test_dwell_times(unused);
    test_autocorrelation(unused);
    test_switch_counts(unused);
    g_kind = ANET_SWITCH_TELEGRAPH;
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_on_fraction),
        cmocka_unit_test(test_dwell_times),
        cmocka_unit_test(test_autocorrelation),
        cmocka_unit_test(test_switch_counts),
        cmocka_unit_test(test_naive_equivalence),
        cmocka_unit_test(test_mean_field),
        cmocka_unit_test(test_frozen),
        cmocka_unit_test(test_next_event),
        cmocka_unit_test(test_degenerate_p),
        cmocka_unit_test(test_determinism),
        cmocka_unit_test(test_stream_per_link),
        cmocka_unit_test(test_events_same_realisation),
        cmocka_unit_test(test_events_law),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
