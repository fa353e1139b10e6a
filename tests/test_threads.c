/* Threads on one sheet (dynamics.threads, sim/forces.c): every method gives
 * the same bits on any number of threads, with either kernel, and the
 * physics checks hold on a 200 x 200 sheet run on several threads. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "testutil.h"

#include "sim/sim.h"

/* A 37 x 29 sheet (rows not a multiple of the blocks, columns not of 8),
 * jittered, diluted, a third of its bonds active and switching, with a soft
 * length of 0.4 so that the kernel's soft path runs too. */
static anet_sim *sized_sheet(int rows, int cols, const char *method, int threads)
{
    char r[64], c[64], m[64], t[64];
    snprintf(r, sizeof r, "network.rows=%d", rows);
    snprintf(c, sizeof c, "network.cols=%d", cols);
    /* relax descends a fixed energy: the mean-field forces */
    const char *sw = strcmp(method, "relax") == 0 ? "activity.switching=\"mean-field\""
                                                  : "activity.switching=\"telegraph\"";
    snprintf(m, sizeof m, "dynamics.method=\"%s\"", method);
    snprintf(t, sizeof t, "dynamics.threads=%d", threads);
    const char *sets[] = {r,
                          c,
                          "network.jitter=0.15",
                          "network.keep=0.97",
                          "activity.pattern=\"uniform\"",
                          "activity.phi=0.35",
                          sw,
                          "activity.force=0.6",
                          "activity.cutoff=0.4",
                          "dynamics.dt=0.01",
                          "dynamics.allow_unstable=true",
                          m,
                          t};
    return make_sim(sets, 13);
}

static anet_sim *odd_sheet(const char *method, int threads)
{
    return sized_sheet(37, 29, method, threads);
}

/* The positions after `steps` steps, compared bit for bit with one thread. */
static void same_bits(const char *method, int steps)
{
    anet_sim *one = odd_sheet(method, 1);
    assert_int_equal(anet_forces_threads(anet_stepper_forces(one->stepper)), 1);
    assert_int_equal(anet_sim_advance(one, steps), ANET_OK);
    const size_t bytes = (size_t)one->lat->n_nodes * sizeof(double);
    const int counts[] = {2, 3};
    for (size_t c = 0; c < sizeof counts / sizeof *counts; c++) {
        anet_sim *many = odd_sheet(method, counts[c]);
        int want = counts[c];
        assert_int_equal(anet_forces_threads(anet_stepper_forces(many->stepper)), want);
        assert_int_equal(anet_sim_advance(many, steps), ANET_OK);
        if (memcmp(one->x, many->x, bytes) != 0 || memcmp(one->y, many->y, bytes) != 0) {
            int n = one->lat->n_nodes, first = 0;
            while (first < n && one->x[first] == many->x[first] && one->y[first] == many->y[first])
                first++;
            fail_msg("%s (%s kernel): %d threads differ from 1 first at node %d (row %d): "
                     "%.17g vs %.17g",
                     method, anet_forces_kernel(anet_stepper_forces(one->stepper)), want, first,
                     first / one->lat->cols, many->x[first], one->x[first]);
        }
        free_sim(many);
    }
    free_sim(one);
}

static void every_method_same_bits(void)
{
    const char *methods[] = {"euler", "heun",           "heun-full", "rk4",
                             "rkc",   "backward-euler", "adaptive",  "relax"};
    for (size_t m = 0; m < sizeof methods / sizeof *methods; m++)
        same_bits(methods[m], 60);
}

/* The study's Heun step fused into one pass over the rows (forces.c,
 * anet_forces_heun) against its two evaluations (ANET_HEUN=unfused), on
 * 1, 2, 3 and 5 threads and sheets of 2 to 37 rows: the same bits. */
static void fused_heun_same_bits(void **state)
{
    (void)state;
    unsetenv("ANET_KERNEL");
    const int sizes[][2] = {{37, 29}, {2, 13}, {3, 50}, {8, 9}};
    for (size_t z = 0; z < sizeof sizes / sizeof *sizes; z++)
        for (int threads = 1; threads <= 5; threads += threads < 3 ? 1 : 2) {
            setenv("ANET_HEUN", "unfused", 1);
            anet_sim *two = sized_sheet(sizes[z][0], sizes[z][1], "heun", threads);
            unsetenv("ANET_HEUN");
            anet_sim *one = sized_sheet(sizes[z][0], sizes[z][1], "heun", threads);
            assert_int_equal(anet_sim_advance(two, 300), ANET_OK);
            assert_int_equal(anet_sim_advance(one, 300), ANET_OK);
            const size_t bytes = (size_t)one->lat->n_nodes * sizeof(double);
            if (memcmp(one->x, two->x, bytes) != 0 || memcmp(one->y, two->y, bytes) != 0)
                fail_msg("%d x %d on %d threads: the fused step differs from the two "
                         "evaluations",
                         sizes[z][0], sizes[z][1], threads);
            free_sim(one);
            free_sim(two);
        }
}

/* More threads than rows: one a row, the same bits. */
static void one_thread_a_row_at_most(void **state)
{
    (void)state;
    const char *base[] = {"network.rows=3",     "network.cols=40",
                          "network.jitter=0.2", "activity.pattern=\"uniform\"",
                          "activity.phi=0.5",   "activity.switching=\"frozen\"",
                          "activity.force=0.5", NULL};
    base[7] = "dynamics.threads=1";
    anet_sim *one = make_sim(base, 8);
    base[7] = "dynamics.threads=9";
    anet_sim *many = make_sim(base, 8);
    assert_int_equal(anet_forces_threads(anet_stepper_forces(many->stepper)), 3);
    assert_int_equal(anet_sim_advance(one, 100), ANET_OK);
    assert_int_equal(anet_sim_advance(many, 100), ANET_OK);
    const size_t bytes = (size_t)one->lat->n_nodes * sizeof(double);
    assert_int_equal(memcmp(one->x, many->x, bytes), 0);
    assert_int_equal(memcmp(one->y, many->y, bytes), 0);
    free_sim(one);
    free_sim(many);
}

static void same_bits_row_kernel(void **state)
{
    (void)state;
    unsetenv("ANET_KERNEL");
    every_method_same_bits();
}

static void same_bits_portable_kernel(void **state)
{
    (void)state;
    setenv("ANET_KERNEL", "portable", 1);
    every_method_same_bits();
    unsetenv("ANET_KERNEL");
}

/* ---- the physics on a 200 x 200 sheet, on several threads ---- */

/* The flat rows x cols sheet's radius of gyration from its layout
 * (sim/lattice.h: x = i + (j mod 2)/2, y = j sqrt(3)/2): the columns'
 * variance, the odd rows' half shift as a two-valued variable, the rows'. */
static double rg_flat(int rows, int cols)
{
    double q = (double)(rows / 2) / rows; /* share of odd rows */
    double vx = ((double)cols * cols - 1.0) / 12.0 + 0.25 * q * (1.0 - q);
    double vy = 0.75 * ((double)rows * rows - 1.0) / 12.0;
    return sqrt(vx + vy);
}

static anet_sim *big_sheet(int threads, const char **more, int n_more)
{
    char t[64];
    snprintf(t, sizeof t, "dynamics.threads=%d", threads);
    const char *sets[16] = {"network.rows=200", "network.cols=200", t};
    for (int i = 0; i < n_more; i++)
        sets[3 + i] = more[i];
    anet_sim *sim = make_sim(sets, 3 + n_more);
    assert_int_equal(anet_forces_threads(anet_stepper_forces(sim->stepper)), threads);
    return sim;
}

/* Rg of the flat sheet, and that the passive sheet does not move from it. */
static void rg0_at_200(void **state)
{
    (void)state;
    for (int threads = 2; threads <= 3; threads++) {
        const char *more[] = {"activity.force=0.0"};
        anet_sim *sim = big_sheet(threads, more, 1);
        assert_close(anet_sim_rg(sim), rg_flat(200, 200), 1e-12 * rg_flat(200, 200));
        assert_int_equal(anet_sim_advance(sim, 200), ANET_OK);
        assert_close(anet_sim_rg(sim), rg_flat(200, 200), 1e-12 * rg_flat(200, 200));
        free_sim(sim);
    }
}

/* Every bond active under mean field: the steady state is the flat sheet
 * scaled by 1 - P f / K, found by FIRE (relax). */
static void uniform_contraction_at_200(void **state)
{
    (void)state;
    for (int threads = 2; threads <= 3; threads++) {
        const char *more[] = {"activity.pattern=\"uniform\"",
                              "activity.phi=1.0",
                              "activity.switching=\"mean-field\"",
                              "activity.p_on=0.5",
                              "activity.force=0.4",
                              "dynamics.method=\"relax\""};
        anet_sim *sim = big_sheet(threads, more, 6);
        assert_int_equal(sim->n_links, sim->lat->n_bonds);
        double scale = 1.0 - 0.5 * 0.4;
        int64_t steps = 0;
        while (steps < 20000 && fabs(anet_sim_rg(sim) / rg_flat(200, 200) - scale) > 1e-10) {
            steps += 500;
            assert_int_equal(anet_sim_advance(sim, steps), ANET_OK);
        }
        print_message("%d threads: Rg / Rg0 = %.12f after %lld iterations (expected %.12f)\n",
                      threads, anet_sim_rg(sim) / rg_flat(200, 200), (long long)steps, scale);
        assert_close(anet_sim_rg(sim) / rg_flat(200, 200), scale, 1e-10);
        assert_bonds_at(sim, scale, 1e-8);
        free_sim(sim);
    }
}

/* The jittered passive 200 x 200 sheet relaxing, with method at dt. */
static anet_sim *relaxing_sheet(const char *method, double dt, int threads)
{
    char m[64], d[64];
    snprintf(m, sizeof m, "dynamics.method=\"%s\"", method);
    snprintf(d, sizeof d, "dynamics.dt=%g", dt);
    const char *more[] = {"network.jitter=0.15",
                          "activity.pattern=\"uniform\"",
                          "activity.phi=0.35",
                          "activity.switching=\"frozen\"",
                          "activity.force=0.0",
                          "activity.cutoff=0.0",
                          m,
                          d};
    return big_sheet(threads, more, 8);
}

/* RMS distance after time t at step dt from a reference state. */
static double rms_error(const char *method, double dt, double t, const anet_sim *ref, int threads)
{
    anet_sim *sim = relaxing_sheet(method, dt, threads);
    assert_int_equal(anet_sim_advance(sim, (int64_t)llround(t / dt)), ANET_OK);
    double s = 0.0;
    int n = sim->lat->n_nodes;
    for (int i = 0; i < n; i++)
        s += pow(sim->x[i] - ref->x[i], 2) + pow(sim->y[i] - ref->y[i], 2);
    free_sim(sim);
    return sqrt(s / n);
}

/* The jittered passive sheet relaxing: each method's order against a fine
 * RK4 run (all on threads). */
static void convergence_order_at_200(void **state)
{
    (void)state;
    const double t = 0.4;
    const struct {
        const char *method;
        double dt, order;
        int threads;
    } cases[] = {{"euler", 0.02, 1.0, 2}, {"heun", 0.02, 2.0, 3}, {"rk4", 0.1, 4.0, 2}};
    anet_sim *ref = relaxing_sheet("rk4", 0.001, 2);
    assert_int_equal(anet_sim_advance(ref, (int64_t)llround(t / 0.001)), ANET_OK);
    for (size_t c = 0; c < sizeof cases / sizeof *cases; c++) {
        double h = cases[c].dt;
        double e2 = rms_error(cases[c].method, h / 2, t, ref, cases[c].threads);
        double e3 = rms_error(cases[c].method, h / 4, t, ref, cases[c].threads);
        double p = log2(e2 / e3);
        print_message("%-5s on %d threads: err %.3e %.3e, order %.3f\n", cases[c].method,
                      cases[c].threads, e2, e3, p);
        if (!(fabs(p - cases[c].order) < 0.25))
            fail_msg("%s: order %.3f, expected %g +- 0.25", cases[c].method, p, cases[c].order);
    }
    free_sim(ref);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(same_bits_row_kernel),
        cmocka_unit_test(same_bits_portable_kernel),
        cmocka_unit_test(one_thread_a_row_at_most),
        cmocka_unit_test(fused_heun_same_bits),
        cmocka_unit_test(rg0_at_200),
        cmocka_unit_test(uniform_contraction_at_200),
        cmocka_unit_test(convergence_order_at_200),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
