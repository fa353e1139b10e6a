/* Tests of the Hessian-vector product and of lambda_max (sim/hessian.h).
 *
 * The checks are independent of the library's own formulas: a gradient of
 * E = H + sum fa |r_a - r_b| written here from the energy, differentiated by
 * central differences; dense spectra from GSL; exact spectra of a dimer and
 * a triangle; the infinite-lattice bound 6 K; and the zero-tension identity
 * (every bond active at L = 1 - f/K has the undeformed spring Hessian).
 */
#include <setjmp.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdint.h>

#include <cmocka.h>

#include <float.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <gsl/gsl_eigen.h>
#include <gsl/gsl_matrix.h>
#include <gsl/gsl_sort_vector.h>
#include <gsl/gsl_vector.h>

#include "sim/hessian.h"
#include "sim/lattice.h"

#define CUTOFF 1e-9

/* ---- helpers ---------------------------------------------------------- */

static uint64_t test_rng_state;

static double test_uniform(void) /* [0, 1) */
{
    uint64_t z = (test_rng_state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 33)) * 0xff51afd7ed558ccdULL;
    z = (z ^ (z >> 33)) * 0xc4ceb9fe1a85ec53ULL;
    z ^= z >> 33;
    return (double)(z >> 11) * 0x1.0p-53;
}

typedef struct {
    anet_lattice *lat;
    double *x, *y; /* current positions */
    double *fa;    /* per-slot active force (zeros) */
    int n2;        /* 2 * n_nodes */
} sheet;

static sheet sheet_new(int rows, int cols)
{
    anet_error err;
    anet_error_reset(&err);
    sheet s;
    s.lat = anet_lattice_alloc(rows, cols, &err);
    assert_non_null(s.lat);
    int n = s.lat->n_nodes;
    s.n2 = 2 * n;
    s.x = malloc(n * sizeof *s.x);
    s.y = malloc(n * sizeof *s.y);
    s.fa = calloc(s.lat->n_slots, sizeof *s.fa);
    assert_non_null(s.x);
    assert_non_null(s.y);
    assert_non_null(s.fa);
    memcpy(s.x, s.lat->x0, n * sizeof *s.x);
    memcpy(s.y, s.lat->y0, n * sizeof *s.y);
    return s;
}

static void sheet_free(sheet *s)
{
    anet_lattice_free(s->lat);
    free(s->x);
    free(s->y);
    free(s->fa);
}

static double *vec_new(int n)
{
    double *v = calloc(n, sizeof *v);
    assert_non_null(v);
    return v;
}

static void vec_random(double *v, int n)
{
    for (int i = 0; i < n; i++)
        v[i] = 2.0 * test_uniform() - 1.0;
}

static double vec_norm(const double *v, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; i++)
        s += v[i] * v[i];
    return sqrt(s);
}

static double vec_dist(const double *u, const double *v, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; i++)
        s += (u[i] - v[i]) * (u[i] - v[i]);
    return sqrt(s);
}

/* Soft length of the smooth-law cases: long enough that most bonds of a
 * deformed sheet lie below it. */
#define SOFT 0.9

/* The active tension's factor, written from the law's definition
 * (docs/methods.md): 1 above ls, the smoothstep of L/ls below. */
static double smoothstep_law(double len, double ls)
{
    if (len >= ls)
        return 1.0;
    double x = len / ls;
    return 3.0 * x * x - 2.0 * x * x * x;
}

/* Gradient of E written from the energy alone: per bond
 * e = (K/2)(L - 1)^2 + fa v(L) with v' = s (the law above),
 * de/dr_b = (K (L - 1) + fa s(L)) (r_b - r_a)/L. */
static void energy_gradient(const anet_lattice *lat, const double *x, const double *y,
                            const double *fa, double ls, double *g)
{
    memset(g, 0, 2 * lat->n_nodes * sizeof *g);
    for (int s = 0; s < lat->n_slots; s++) {
        if (lat->km[s] == 0.0)
            continue;
        int a = lat->slot_a[s], b = lat->slot_b[s];
        double dx = x[b] - x[a], dy = y[b] - y[a];
        double len = hypot(dx, dy);
        double coef =
            (lat->km[s] * (len - 1.0) + (fa ? fa[s] * smoothstep_law(len, ls) : 0.0)) / len;
        g[2 * b] += coef * dx;
        g[2 * b + 1] += coef * dy;
        g[2 * a] -= coef * dx;
        g[2 * a + 1] -= coef * dy;
    }
}

/* Central difference of the gradient along v: (g(r + h v) - g(r - h v)) / 2h. */
static void fd_hessian_vector(const anet_lattice *lat, const double *x, const double *y,
                              const double *fa, double ls, const double *v, double h, double *out)
{
    int n = lat->n_nodes;
    double *xs = malloc(n * sizeof *xs), *ys = malloc(n * sizeof *ys);
    double *gp = vec_new(2 * n), *gm = vec_new(2 * n);
    assert_non_null(xs);
    assert_non_null(ys);
    for (int sign = -1; sign <= 1; sign += 2) {
        for (int i = 0; i < n; i++) {
            xs[i] = x[i] + sign * h * v[2 * i];
            ys[i] = y[i] + sign * h * v[2 * i + 1];
        }
        energy_gradient(lat, xs, ys, fa, ls, sign > 0 ? gp : gm);
    }
    for (int i = 0; i < 2 * n; i++)
        out[i] = (gp[i] - gm[i]) / (2.0 * h);
    free(xs);
    free(ys);
    free(gp);
    free(gm);
}

/* Dense 2N x 2N matrix, column by column from the product. */
static gsl_matrix *dense_hessian(const anet_lattice *lat, const double *x, const double *y,
                                 const double *fa, double cutoff)
{
    int n2 = 2 * lat->n_nodes;
    gsl_matrix *m = gsl_matrix_alloc(n2, n2);
    assert_non_null(m);
    double *e = vec_new(n2), *col = vec_new(n2);
    for (int j = 0; j < n2; j++) {
        e[j] = 1.0;
        anet_hessian_apply(lat, x, y, fa, cutoff, e, col);
        e[j] = 0.0;
        for (int i = 0; i < n2; i++)
            gsl_matrix_set(m, i, j, col[i]);
    }
    free(e);
    free(col);
    return m;
}

/* All eigenvalues, ascending. Destroys m. */
static gsl_vector *dense_eigenvalues(gsl_matrix *m)
{
    gsl_vector *ev = gsl_vector_alloc(m->size1);
    gsl_eigen_symm_workspace *ws = gsl_eigen_symm_alloc(m->size1);
    assert_non_null(ev);
    assert_non_null(ws);
    assert_int_equal(gsl_eigen_symm(m, ev, ws), 0);
    gsl_eigen_symm_free(ws);
    gsl_sort_vector(ev);
    return ev;
}

static double max_asymmetry(const gsl_matrix *m)
{
    double worst = 0.0, big = 0.0;
    for (size_t i = 0; i < m->size1; i++)
        for (size_t j = 0; j < m->size2; j++) {
            worst = fmax(worst, fabs(gsl_matrix_get(m, i, j) - gsl_matrix_get(m, j, i)));
            big = fmax(big, fabs(gsl_matrix_get(m, i, j)));
        }
    return worst / big;
}

static double lambda_max(const sheet *s, const double *fa, int max_iter, double rel_tol)
{
    double lam = NAN;
    assert_int_equal(
        anet_hessian_lambda_max(s->lat, s->x, s->y, fa, CUTOFF, max_iter, rel_tol, &lam), ANET_OK);
    assert_true(isfinite(lam));
    return lam;
}

/* Lanczos steps lambda_max takes at rel_tol: the API does not report it, but
 * the iteration is deterministic, so the result with max_iter = m is the m-th
 * Ritz value until it stops; the smallest m that reproduces the unbounded
 * result bit for bit is the number of steps taken. */
static int lanczos_steps(const sheet *s, const double *fa, double rel_tol, double *lam)
{
    double full = lambda_max(s, fa, 0, rel_tol);
    int lo = 0, hi = 1; /* lambda(lo) != full (lo = 0: not tried), lambda(hi) == full? */
    while (lambda_max(s, fa, hi, rel_tol) != full) {
        lo = hi;
        hi *= 2;
        if (hi >= s->n2) {
            hi = s->n2;
            break;
        }
    }
    while (hi - lo > 1) {
        int mid = lo + (hi - lo) / 2;
        if (lambda_max(s, fa, mid, rel_tol) == full)
            hi = mid;
        else
            lo = mid;
    }
    *lam = full;
    return hi;
}

static double seconds_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* Jitters positions by up to +-amp, then stretches x by sx and y by sy. */
static void deform(sheet *s, double amp, double sx, double sy)
{
    for (int i = 0; i < s->lat->n_nodes; i++) {
        s->x[i] = sx * (s->lat->x0[i] + amp * (2.0 * test_uniform() - 1.0));
        s->y[i] = sy * (s->lat->y0[i] + amp * (2.0 * test_uniform() - 1.0));
    }
}

/* ---- tests ------------------------------------------------------------ */

/* What the other tests assume of the lattice: the documented bond count and
 * unit rest length of every kept bond. */
static void test_lattice_assumptions(void **state)
{
    (void)state;
    const int sizes[][2] = {{1, 2}, {4, 5}, {12, 12}, {7, 3}};
    for (size_t t = 0; t < sizeof sizes / sizeof sizes[0]; t++) {
        sheet s = sheet_new(sizes[t][0], sizes[t][1]);
        int rows = sizes[t][0], cols = sizes[t][1], bonds = 0;
        for (int k = 0; k < s.lat->n_slots; k++) {
            if (s.lat->km[k] == 0.0)
                continue;
            bonds++;
            int a = s.lat->slot_a[k], b = s.lat->slot_b[k];
            double len = hypot(s.x[b] - s.x[a], s.y[b] - s.y[a]);
            assert_true(fabs(len - 1.0) < 1e-14);
        }
        assert_int_equal(bonds, rows * (cols - 1) + (rows - 1) * (2 * cols - 1));
        sheet_free(&s);
    }
}

/* The product against central differences of the gradient written above, on
 * a jittered sheet stretched along x and compressed along y, with contractile
 * and extensile links, some bonds removed (one with a stale active force). */
static void test_matches_finite_differences(void **state)
{
    (void)state;
    test_rng_state = 11;
    sheet s = sheet_new(6, 7);
    deform(&s, 0.12, 1.15, 0.85);
    for (int k = 0; k < s.lat->n_slots; k++) {
        if (s.lat->km[k] == 0.0)
            continue;
        if (k % 5 == 0)
            s.fa[k] = 0.8;
        else if (k % 5 == 2)
            s.fa[k] = -0.45;
        else if (k % 13 == 4) {
            s.lat->km[k] = 0.0; /* removed by "dilution": must contribute nothing */
            s.fa[k] = 0.6;
        }
    }
    /* bond lengths span both sides of the rest length */
    double lmin = INFINITY, lmax = 0.0;
    for (int k = 0; k < s.lat->n_slots; k++) {
        if (s.lat->km[k] == 0.0)
            continue;
        int a = s.lat->slot_a[k], b = s.lat->slot_b[k];
        double len = hypot(s.x[b] - s.x[a], s.y[b] - s.y[a]);
        lmin = fmin(lmin, len);
        lmax = fmax(lmax, len);
    }
    assert_true(lmin < 0.85 && lmax > 1.15);

    double *v = vec_new(s.n2), *hv = vec_new(s.n2), *fd = vec_new(s.n2);
    double *hv0 = vec_new(s.n2);
    /* the study's law (a tiny soft length) and the smooth one with most bonds
     * below the soft length */
    const double softs[] = {CUTOFF, SOFT};
    for (int c = 0; c < 2; c++) {
        double ls = softs[c], worst = 0.0, active_share = INFINITY;
        for (int trial = 0; trial < 8; trial++) {
            if (trial < 5) {
                vec_random(v, s.n2);
            } else {
                memset(v, 0, s.n2 * sizeof *v);
                v[(trial * 17) % s.n2] = 1.0; /* single coordinates */
            }
            anet_hessian_apply(s.lat, s.x, s.y, s.fa, ls, v, hv);
            fd_hessian_vector(s.lat, s.x, s.y, s.fa, ls, v, 1e-5, fd);
            double rel = vec_dist(hv, fd, s.n2) / vec_norm(fd, s.n2);
            worst = fmax(worst, rel);
            assert_true(rel < 1e-6);
            /* the active terms are a visible part of the product */
            anet_hessian_apply(s.lat, s.x, s.y, NULL, ls, v, hv0);
            active_share = fmin(active_share, vec_dist(hv, hv0, s.n2) / vec_norm(hv, s.n2));
        }
        assert_true(active_share > 1e-2);
        print_message("soft length %g: worst relative error %.2e, active share >= %.2f\n", ls,
                      worst, active_share);
    }
    /* springs only: against the gradient without active forces */
    vec_random(v, s.n2);
    anet_hessian_apply(s.lat, s.x, s.y, NULL, CUTOFF, v, hv);
    fd_hessian_vector(s.lat, s.x, s.y, NULL, CUTOFF, v, 1e-5, fd);
    assert_true(vec_dist(hv, fd, s.n2) / vec_norm(fd, s.n2) < 1e-6);
    free(v);
    free(hv);
    free(fd);
    free(hv0);
    sheet_free(&s);
}

/* Dimer (1 x 2 sheet): the 4x4 Hessian [[B, -B], [-B, B]] has eigenvalues
 * 2K (along the bond), 2t (across, t = K (1 - 1/L) + fa/L) and 0, 0. */
static void test_dimer(void **state)
{
    (void)state;
    sheet s = sheet_new(1, 2);
    int bond = -1;
    for (int k = 0; k < s.lat->n_slots; k++)
        if (s.lat->km[k] != 0.0)
            bond = k;
    assert_true(bond >= 0);
    const struct {
        double len, f;
    } cases[] = {{1.0, 0.0}, {1.5, 0.7}, {1.5, -0.3}, {0.5, 2.0}, {0.3, 3.0}, {2.0, -4.0}};
    for (size_t c = 0; c < sizeof cases / sizeof cases[0]; c++) {
        double len = cases[c].len, f = cases[c].f;
        /* tilted bond, so the direction is not a coordinate axis */
        s.x[0] = 0.2;
        s.y[0] = -0.1;
        s.x[1] = 0.2 + len * 0.6;
        s.y[1] = -0.1 + len * 0.8;
        s.fa[bond] = f;
        double t = (1.0 - 1.0 / len) + f / len;
        double expect = 2.0 * fmax(1.0, t);
        double lam = lambda_max(&s, s.fa, 100, 1e-14);
        assert_true(fabs(lam - expect) <= 1e-12 * expect);
        gsl_matrix *m = dense_hessian(s.lat, s.x, s.y, s.fa, CUTOFF);
        gsl_vector *ev = dense_eigenvalues(m);
        double want[4] = {0.0, 0.0, 2.0, 2.0 * t};
        for (int i = 1; i < 4; i++) /* ascending, as GSL's sorted spectrum */
            for (int j = i; j > 0 && want[j] < want[j - 1]; j--) {
                double tmp = want[j];
                want[j] = want[j - 1];
                want[j - 1] = tmp;
            }
        for (int i = 0; i < 4; i++)
            assert_true(fabs(gsl_vector_get(ev, i) - want[i]) < 1e-12);
        gsl_vector_free(ev);
        gsl_matrix_free(m);
    }
    sheet_free(&s);
}

/* Equilateral triangle at rest (a hand-made three-slot network: the product
 * reads only slot_a, slot_b, km, n_nodes, n_slots): eigenvalues 0, 0, 0
 * (rigid motions), 3/2, 3/2 and 3 (breathing) in units of K. */
static void test_triangle(void **state)
{
    (void)state;
    int sa[4] = {0, 1, 2, 0}, sb[4] = {1, 2, 0, 0};
    double km[4] = {1.0, 1.0, 1.0, 0.0}; /* last slot: padding */
    double x[3] = {0.0, 1.0, 0.5}, y[3] = {0.0, 0.0, sqrt(3.0) / 2.0};
    anet_lattice tri;
    memset(&tri, 0, sizeof tri);
    tri.rows = 1;
    tri.cols = 3;
    tri.n_nodes = 3;
    tri.n_slots = 4;
    tri.n_bonds_intact = tri.n_bonds = 3;
    tri.slot_a = sa;
    tri.slot_b = sb;
    tri.km = km;
    tri.x0 = x;
    tri.y0 = y;
    gsl_matrix *m = dense_hessian(&tri, x, y, NULL, CUTOFF);
    assert_true(max_asymmetry(m) < 1e-15);
    gsl_vector *ev = dense_eigenvalues(m);
    const double want[6] = {0.0, 0.0, 0.0, 1.5, 1.5, 3.0};
    for (int i = 0; i < 6; i++)
        assert_true(fabs(gsl_vector_get(ev, i) - want[i]) < 1e-12);
    double lam = NAN;
    assert_int_equal(anet_hessian_lambda_max(&tri, x, y, NULL, CUTOFF, 50, 1e-14, &lam), ANET_OK);
    assert_true(fabs(lam - 3.0) < 1e-12);
    gsl_vector_free(ev);
    gsl_matrix_free(m);
}

/* A bond of zero length has no direction: its block is K I (the Jacobian of
 * the force kernel's K d there), with no active term whatever the soft
 * length. Below the soft length the block is the smooth law's: eigenvalues
 * 2 k_l = 2 (K + fa s'(L)) along the bond and 2 t = 2 (K (1 - 1/L) + fa s/L)
 * across it, bounded as L -> 0; with a tiny soft length the study's f/L. */
static void test_zero_length_bond(void **state)
{
    (void)state;
    sheet s = sheet_new(1, 2);
    const double fa = 2.5;
    for (int k = 0; k < s.lat->n_slots; k++)
        if (s.lat->km[k] != 0.0)
            s.fa[k] = fa;
    const double softs[] = {0.0, CUTOFF, 0.3};
    double v[4] = {0.3, -1.1, 0.7, 0.25}, out[4];
    for (int c = 0; c < 3; c++) {
        s.x[0] = s.x[1] = 0.3;
        s.y[0] = s.y[1] = 0.4;
        anet_hessian_apply(s.lat, s.x, s.y, s.fa, softs[c], v, out);
        /* K I on u = v_1 - v_0: out_0 = -u, out_1 = +u */
        double ux = v[2] - v[0], uy = v[3] - v[1];
        assert_true(fabs(out[0] + ux) < 1e-15 && fabs(out[1] + uy) < 1e-15);
        assert_true(fabs(out[2] - ux) < 1e-15 && fabs(out[3] - uy) < 1e-15);
        double lam = NAN;
        assert_int_equal(anet_hessian_lambda_max(s.lat, s.x, s.y, s.fa, softs[c], 10, 1e-14, &lam),
                         ANET_OK);
        assert_true(fabs(lam - 2.0) < 1e-13);
    }
    /* below the soft length: the smooth law's blocks, from finite differences
     * of the law written in this file */
    const double ls = 0.3;
    const double lens[] = {1e-6, 0.05, 0.15, 0.29};
    for (int l = 0; l < 4; l++) {
        double len = lens[l], h = 1e-7 * ls;
        s.x[1] = s.x[0] + 0.6 * len;
        s.y[1] = s.y[0] + 0.8 * len;
        double kl =
            1.0 + fa * (smoothstep_law(len + h, ls) - smoothstep_law(len - h, ls)) / (2 * h);
        double t = (1.0 - 1.0 / len) + fa * smoothstep_law(len, ls) / len;
        double lam = NAN;
        assert_int_equal(anet_hessian_lambda_max(s.lat, s.x, s.y, s.fa, ls, 10, 1e-14, &lam),
                         ANET_OK);
        double want = 2.0 * fmax(kl, t);
        assert_true(fabs(lam - want) <= 1e-6 * want);
        /* the active stiffness stays below 3 fa / (2 ls) */
        assert_true(kl - 1.0 <= 1.5 * fa / ls + 1e-6); /* finite-difference rounding */
        assert_true(t - (1.0 - 1.0 / len) <= 1.5 * fa / ls + 1e-6);
        /* the bound counts positive curvature only */
        double work[2];
        double bound = anet_hessian_gershgorin(s.lat, s.x, s.y, s.fa, ls, work);
        print_message("L = %g: lambda_max %.12g, bound %.12g\n", len, lam, bound);
        /* Lanczos rounds at eps times the spectrum's width (2 |t| ~ 5e6 at L = 1e-6) */
        assert_true(bound >= lam - 1e-14 * fmax(lam, 2.0 * fabs(t)));
        assert_true(bound <= 2.0 * fmax(fmax(kl, t), 0.0) * (1.0 + 1e-6));
    }
    /* with a tiny soft length, just above it the block is the study's: huge but finite */
    s.x[1] = s.x[0] + 2.0 * CUTOFF;
    s.y[1] = s.y[0];
    double lam = lambda_max(&s, s.fa, 10, 1e-14);
    double t = (1.0 - 1.0 / (2.0 * CUTOFF)) + fa / (2.0 * CUTOFF);
    assert_true(fabs(lam - 2.0 * t) <= 1e-9 * 2.0 * t);
    sheet_free(&s);
}

/* 4 x 5 sheet: dense matrix from the product is symmetric, and lambda_max
 * agrees with the top of its GSL spectrum; at rest it has exactly three
 * zero modes (two translations, one rotation). */
static void test_dense_spectrum(void **state)
{
    (void)state;
    test_rng_state = 23;
    for (int config = 0; config < 3; config++) {
        sheet s = sheet_new(4, 5);
        if (config >= 1) {
            deform(&s, 0.15, config == 1 ? 0.8 : 1.2, config == 1 ? 0.9 : 1.1);
            for (int k = 0; k < s.lat->n_slots; k++)
                if (s.lat->km[k] != 0.0)
                    s.fa[k] = (k % 3 == 0) ? 0.9 : (k % 3 == 1 ? -0.6 : 0.0);
        }
        const double *fa = config >= 1 ? s.fa : NULL;
        gsl_matrix *m = dense_hessian(s.lat, s.x, s.y, fa, CUTOFF);
        assert_true(max_asymmetry(m) < 1e-14);
        gsl_vector *ev = dense_eigenvalues(m);
        double top = gsl_vector_get(ev, s.n2 - 1);
        for (int tol = 0; tol < 2; tol++) {
            double lam = lambda_max(&s, fa, 1000, tol == 0 ? 1e-12 : 1e-10);
            assert_true(fabs(lam - top) <= 1e-9 * fabs(top));
        }
        /* a full Krylov space (max_iter = 2N) is exact */
        double lam_full = lambda_max(&s, fa, s.n2, 0.0);
        assert_true(fabs(lam_full - top) <= 1e-12 * fabs(top));
        if (config == 0) {
            int zeros = 0;
            for (int i = 0; i < s.n2; i++)
                zeros += fabs(gsl_vector_get(ev, i)) < 1e-10;
            assert_int_equal(zeros, 3);
            assert_true(gsl_vector_get(ev, 0) > -1e-12);
            assert_true(top < 6.0);
            print_message("4x5 at rest: lambda_max = %.12f (dense %.12f)\n", lam_full, top);
        } else {
            print_message("4x5 deformed, active: lambda in [%.6f, %.6f]\n", gsl_vector_get(ev, 0),
                          top);
        }
        gsl_vector_free(ev);
        gsl_matrix_free(m);
        sheet_free(&s);
    }
}

/* Undeformed intact sheets, springs only: lambda_max grows with the sheet
 * (a sheet's Hessian is dominated by that of any larger sheet restricted to
 * it) and stays below 6 K, the top of the infinite lattice's band (the
 * dynamical matrix at the M point), approaching it: 50 x 50 in (5.9, 6]. */
static void test_sheet_below_six(void **state)
{
    (void)state;
    const int sizes[] = {4, 8, 12, 25, 50};
    double prev = 0.0;
    for (size_t i = 0; i < sizeof sizes / sizeof sizes[0]; i++) {
        sheet s = sheet_new(sizes[i], sizes[i]);
        double lam = lambda_max(&s, NULL, 0, 1e-12);
        print_message("%dx%d at rest, springs only: lambda_max = %.10f\n", sizes[i], sizes[i], lam);
        assert_true(lam < 6.0);
        assert_true(lam > prev);
        if (sizes[i] <= 12) { /* against the dense spectrum */
            gsl_matrix *m = dense_hessian(s.lat, s.x, s.y, NULL, CUTOFF);
            gsl_vector *ev = dense_eigenvalues(m);
            double top = gsl_vector_get(ev, s.n2 - 1);
            assert_true(fabs(lam - top) <= 1e-10 * top);
            gsl_vector_free(ev);
            gsl_matrix_free(m);
        }
        prev = lam;
        if (sizes[i] == 50) {
            assert_true(lam > 5.9);
            /* top of the dense spectrum (GSL gsl_eigen_symm on the 5000 x 5000
             * matrix, 2 minutes, computed once); the next eigenvalue is
             * 5.993613825411, only 8e-9 relative below: Lanczos must resolve
             * the pair */
            assert_true(fabs(lam - 5.993613872035677) <= 1e-11 * lam);
        }
        sheet_free(&s);
    }
}

/* Uniform contraction (f > 0) or dilation (f < 0) to L = 1 - f/K with every
 * bond active at f: the tension K (L - 1) + f vanishes, so each block is
 * K n n^T with the undeformed n, the Hessian equals the undeformed
 * springs-only one and so does lambda_max. */
static void test_zero_tension(void **state)
{
    (void)state;
    test_rng_state = 5;
    const double forces[] = {0.3, -0.25, 0.8};
    for (size_t c = 0; c < sizeof forces / sizeof forces[0]; c++) {
        sheet s = sheet_new(12, 12);
        double ref = lambda_max(&s, NULL, 0, 1e-12);
        double f = forces[c], len = 1.0 - f;
        double *v = vec_new(s.n2), *h0 = vec_new(s.n2), *h1 = vec_new(s.n2);
        vec_random(v, s.n2);
        anet_hessian_apply(s.lat, s.x, s.y, NULL, CUTOFF, v, h0);
        for (int i = 0; i < s.lat->n_nodes; i++) {
            s.x[i] = len * s.lat->x0[i] + 3.0; /* a translation, too */
            s.y[i] = len * s.lat->y0[i] - 1.0;
        }
        for (int k = 0; k < s.lat->n_slots; k++)
            s.fa[k] = s.lat->km[k] != 0.0 ? f : 0.0;
        anet_hessian_apply(s.lat, s.x, s.y, s.fa, CUTOFF, v, h1);
        assert_true(vec_dist(h0, h1, s.n2) <= 1e-13 * vec_norm(h0, s.n2));
        /* springs alone at the contracted shape differ (transverse 1 - 1/L) */
        anet_hessian_apply(s.lat, s.x, s.y, NULL, CUTOFF, v, h1);
        assert_true(vec_dist(h0, h1, s.n2) > 1e-2 * vec_norm(h0, s.n2));
        double lam = lambda_max(&s, s.fa, 0, 1e-12);
        assert_true(fabs(lam - ref) <= 1e-10 * ref);
        print_message("12x12 zero tension at f = %+.2f (L = %.2f): lambda_max = %.12f, "
                      "undeformed %.12f\n",
                      f, len, lam, ref);
        free(v);
        free(h0);
        free(h1);
        sheet_free(&s);
    }
}

/* Cost of a product on the reference 50 x 50 sheet and Lanczos steps. */
static void test_cost(void **state)
{
    (void)state;
    test_rng_state = 99;
    sheet s = sheet_new(50, 50);
    double *v = vec_new(s.n2), *out = vec_new(s.n2);
    vec_random(v, s.n2);
    const int reps = 2000;
    double t0 = seconds_now(), sink = 0.0;
    for (int r = 0; r < reps; r++) {
        v[r % s.n2] += 1e-3;
        anet_hessian_apply(s.lat, s.x, s.y, NULL, CUTOFF, v, out);
        sink += out[r % s.n2];
    }
    double per = (seconds_now() - t0) / reps;
    assert_true(isfinite(sink));
    print_message("50x50 product: %.2f us (%d slots, %.2f ns per slot)\n", 1e6 * per,
                  s.lat->n_slots, 1e9 * per / s.lat->n_slots);

    const int sizes[] = {12, 50};
    for (int i = 0; i < 2; i++) {
        sheet t = sheet_new(sizes[i], sizes[i]);
        double lam;
        t0 = seconds_now();
        double lam1 = lambda_max(&t, NULL, 0, 1e-10);
        double once = seconds_now() - t0;
        int steps = lanczos_steps(&t, NULL, 1e-10, &lam);
        assert_true(lam == lam1);
        print_message("%dx%d springs only, rel_tol 1e-10: lambda_max = %.12f after %d Lanczos "
                      "steps (%.3f s)\n",
                      sizes[i], sizes[i], lam, steps, once);
        sheet_free(&t);
    }
    free(v);
    free(out);
    sheet_free(&s);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(test_lattice_assumptions),
        cmocka_unit_test(test_matches_finite_differences),
        cmocka_unit_test(test_dimer),
        cmocka_unit_test(test_triangle),
        cmocka_unit_test(test_zero_length_bond),
        cmocka_unit_test(test_dense_spectrum),
        cmocka_unit_test(test_sheet_below_six),
        cmocka_unit_test(test_zero_tension),
        cmocka_unit_test(test_cost),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
