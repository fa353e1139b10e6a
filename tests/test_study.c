/* The study layer (src/study): the convergence-order fit on exact power
 * laws, the bisection of a stability limit on tests with a known
 * threshold, the run's scene (a copy with keys set) against the same keys
 * set as text and parsed, and the run driver on a sheet at rest, whose Rg
 * and cost are known exactly. */
#include "testutil.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim/sim.h"
#include "study/limits.h"
#include "study/study.h"

static void fit_order_of_exact_power_laws(void **state)
{
    (void)state;
    const double orders[] = {1.0, 2.0, 4.0, 0.5};
    for (size_t c = 0; c < sizeof orders / sizeof *orders; c++) {
        double h[6], e[6];
        for (int k = 0; k < 6; k++) {
            h[k] = 0.1 / (double)(1 << k);
            e[k] = 3.0 * pow(h[k], orders[c]);
        }
        print_message("order %g: fitted %.15g\n", orders[c], anet_study_fit_order(h, e, 6));
        assert_close(anet_study_fit_order(h, e, 6), orders[c], 1e-12);
    }
}

static void fit_order_skips_points_outside_the_regime(void **state)
{
    (void)state;
    /* order 2 through the middle points; the first beyond 1 b, the last
     * below the reference's floor, one not finite: all skipped */
    double h[6] = {8.0, 0.1, 0.05, 0.025, 0.0125, 1e-9};
    double e[6] = {2.0, 1e-2, 2.5e-3, 6.25e-4, INFINITY, 1e-13};
    assert_close(anet_study_fit_order(h, e, 6), 2.0, 1e-12);
    /* one usable point: no order */
    double e1[6] = {2.0, 1e-2, NAN, INFINITY, 5.0, 1e-13};
    assert_true(isnan(anet_study_fit_order(h, e1, 6)));
    assert_true(isnan(anet_study_fit_order(h, e, 0)));
}

typedef struct {
    double limit; /* passes at dt <= limit */
    int calls;
    int fail_at; /* the call that reports a failure (0: none) */
} threshold;

static int below(void *ctx, double dt, int *pass, anet_error *err)
{
    threshold *t = ctx;
    if (++t->calls == t->fail_at)
        return anet_error_set(err, ANET_ENOMEM, "out of memory at call %d", t->calls);
    *pass = dt <= t->limit;
    return ANET_OK;
}

static void bisection_finds_a_known_limit(void **state)
{
    (void)state;
    /* guesses on either side of the threshold, near and far (the bracket
     * grows by halving or doubling) */
    const double guesses[] = {0.3712, 0.2, 1.0, 0.01, 20.0, 0.3712 * 4000.0};
    for (size_t g = 0; g < sizeof guesses / sizeof *guesses; g++) {
        threshold t = {0.3712, 0, 0};
        anet_error err;
        anet_error_reset(&err);
        double got = 0.0;
        assert_int_equal(anet_limits_bisect(below, &t, guesses[g], &got, &err), ANET_OK);
        print_message("guess %g: limit %.12g after %d tests\n", guesses[g], got, t.calls);
        /* the largest passing dt, within 2^-30 of the bracket's log width
         * (a factor 2 or 4 here): relative 1.3e-9 */
        assert_true(got <= t.limit);
        assert_close(got / t.limit, 1.0, 1.3e-9);
    }
}

static void bisection_without_a_bracket(void **state)
{
    (void)state;
    anet_error err;
    anet_error_reset(&err);
    double got = 0.0;
    /* never passes within 12 halvings of the guess, or always passes */
    threshold never = {1e-9, 0, 0}, always = {INFINITY, 0, 0};
    assert_int_equal(anet_limits_bisect(below, &never, 1.0, &got, &err), ANET_OK);
    assert_true(isnan(got));
    assert_int_equal(never.calls, 12);
    assert_int_equal(anet_limits_bisect(below, &always, 1.0, &got, &err), ANET_OK);
    assert_true(isnan(got));
    assert_int_equal(always.calls, 13); /* the first bracket end, then 12 doublings */
    /* a failing test stops the search with its error */
    threshold broken = {0.5, 0, 5};
    assert_int_equal(anet_limits_bisect(below, &broken, 1.0, &got, &err), ANET_ENOMEM);
    assert_string_equal(err.text, "out of memory at call 5");
}

/* The resolved text of a scene. */
static char *written(const anet_scene *s)
{
    char *buf = NULL;
    size_t n = 0;
    FILE *f = open_memstream(&buf, &n);
    assert_non_null(f);
    assert_int_equal(anet_scene_write(s, f), ANET_OK);
    fclose(f);
    return buf;
}

static void run_scene_equals_the_keys_set_as_text(void **state)
{
    (void)state;
    const char *user[] = {"network.rows=8", "network.cols=9",
                          "protocol=({ force = [0.5, 1.0]; time = 30.0; })"};
    anet_error err;
    anet_error_reset(&err);
    anet_scene *base = anet_scene_load(NULL, user, 3, &err);
    assert_non_null(base);
    const anet_study_run runs[] = {
        {"rkc", 0.05, 1e-6, ANET_SWITCH_EVENTS, 7, 1.25, 12.0, 10.0, 0},
        {"adaptive", 0.2, 1e-4, ANET_SWITCH_FROZEN, -1, 0.0, 3.0, -1.0, 0},
        {"relax", 0.1, 1e-6, ANET_SWITCH_MEAN_FIELD, -1, -0.5, 400.0, 360.0, 0},
    };
    for (size_t k = 0; k < sizeof runs / sizeof *runs; k++) {
        const anet_study_run *r = &runs[k];
        char m[96], d[64], t[64], sw[64], seed[64], p[160];
        snprintf(m, sizeof m, "dynamics.method=\"%s\"", r->method);
        snprintf(d, sizeof d, "dynamics.dt=%.17g", r->dt);
        snprintf(t, sizeof t, "dynamics.tolerance=%.17g", r->tol);
        snprintf(sw, sizeof sw, "activity.switching=\"%s\"",
                 anet_scene_switching_name(r->switching));
        snprintf(p, sizeof p, "protocol=({ force = %.17g; time = %.17g; })", r->force, r->t_end);
        snprintf(seed, sizeof seed, "activity.seed=%ld", r->seed);
        const char *sets[] = {
            user[0], user[1], user[2], m, d, t, sw, p, "dynamics.allow_unstable=true", seed};
        anet_scene *parsed = anet_scene_load(NULL, sets, r->seed >= 0 ? 10 : 9, &err);
        assert_non_null(parsed);
        anet_scene *copy = anet_study_scene(base, r, &err);
        assert_non_null(copy);
        char *a = written(parsed), *b = written(copy);
        if (strcmp(a, b) != 0)
            print_message("run %zu: the copy differs from the parsed scene\n%s\n---\n%s\n", k, a,
                          b);
        assert_string_equal(a, b);
        free(a);
        free(b);
        anet_scene_free(parsed);
        anet_scene_free(copy);
    }
    anet_scene_free(base);
}

static double rg_of(const double *x, const double *y, int n)
{
    double cx = 0, cy = 0, s = 0;
    for (int i = 0; i < n; i++) {
        cx += x[i] / n;
        cy += y[i] / n;
    }
    for (int i = 0; i < n; i++)
        s += (x[i] - cx) * (x[i] - cx) + (y[i] - cy) * (y[i] - cy);
    return sqrt(s / n);
}

/* A sheet at rest (f = 0, no jitter) stays at rest: the averaged Rg is the
 * lattice's, the positions do not move, and heun costs two force
 * evaluations a step. */
static void run_at_rest(void **state)
{
    (void)state;
    const char *sets[] = {"network.rows=6", "network.cols=7", "network.jitter=0.0"};
    anet_error err;
    anet_error_reset(&err);
    anet_scene *base = anet_scene_load(NULL, sets, 3, &err);
    assert_non_null(base);
    anet_sim *rest = anet_sim_alloc(base, &err);
    assert_non_null(rest);
    const int n = rest->lat->n_nodes;
    double *x = malloc((size_t)n * sizeof *x), *y = malloc((size_t)n * sizeof *y);
    anet_study_run r = {"heun", 0.01, 1e-6, ANET_SWITCH_TELEGRAPH, 3, 0.0, 2.0, 1.0, 0};
    anet_study_result res;
    assert_int_equal(anet_study_run_one(base, &r, x, y, &res, &err), ANET_OK);
    assert_int_equal(res.status, ANET_STUDY_DONE);
    assert_int_equal(res.evals, 2 * 200);
    const double rg = rg_of(rest->x, rest->y, n);
    assert_close(res.rg, rg, 1e-12);
    assert_close(res.rg_first, rg, 1e-12);
    assert_close(res.rg_second, rg, 1e-12);
    assert_close(anet_study_rms(x, y, rest->x, rest->y, n), 0.0, 1e-12);
    /* a budget smaller than the run: given up, nothing averaged */
    r.budget = 100;
    assert_int_equal(anet_study_run_one(base, &r, x, y, &res, &err), ANET_OK);
    assert_int_equal(res.status, ANET_STUDY_OVER);
    assert_true(isnan(res.rg) && isnan(x[0]));
    assert_string_equal(anet_study_status_name(res.status), "over-budget");
    /* an unknown method is the run's build failing, not a result */
    r.method = "leapfrog";
    assert_int_not_equal(anet_study_run_one(base, &r, x, y, &res, &err), ANET_OK);
    free(x);
    free(y);
    anet_sim_free(rest);
    anet_scene_free(base);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(fit_order_of_exact_power_laws),
        cmocka_unit_test(fit_order_skips_points_outside_the_regime),
        cmocka_unit_test(bisection_finds_a_known_limit),
        cmocka_unit_test(bisection_without_a_bracket),
        cmocka_unit_test(run_scene_equals_the_keys_set_as_text),
        cmocka_unit_test(run_at_rest),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
