/* Physics of the steppers and forces against exact results: dimer
 * relaxation, convergence orders against a tiny-step reference, uniform
 * contraction, conservation of the centre of mass, forces as the gradient of
 * the frozen-state energy, and the zero-length bond. */
#include "testutil.h"

#include "sim/hessian.h"
#include "core/stats.h"
#include "sim/observables.h"
#include "sim/stability.h"
#include "sim/stepper.h"

#include <float.h>
#include <string.h>

#include "sim/forces.h"
#include "sim/observables.h"

/* ---- forces ---- */

/* E = H + sum fa |d| over slots, computed independently of the kernel */
/* The active potential per unit force, written from the law's definition
 * (docs/methods.md): L - ls/2 above the soft length ls, and below it the
 * integral of the smoothstep 3 x^2 - 2 x^3 (x = L/ls), ls (x^3 - x^4/2). */
static double soft_potential(double l, double ls)
{
    if (l >= ls)
        return l - ls / 2.0;
    double x = l / ls;
    return ls * (pow(x, 3) - pow(x, 4) / 2.0);
}

static double energy_e(const anet_lattice *lat, const double *x, const double *y, const double *fa,
                       double ls)
{
    double e = 0.0;
    for (int s = 0; s < lat->n_slots; s++) {
        int a = lat->slot_a[s], b = lat->slot_b[s];
        double l = hypot(x[b] - x[a], y[b] - y[a]);
        e += 0.5 * lat->km[s] * (l - 1.0) * (l - 1.0) + (fa ? fa[s] * soft_potential(l, ls) : 0.0);
    }
    return e;
}

/* Forces of both kernels against central differences of E (written above),
 * for the study's law (tiny soft length) and with most bonds below the
 * soft length (0.9 on a sheet with bonds of 0.7 .. 1.3). */
static void forces_match_gradient(double ls)
{
    const char *sets[] = {"network.rows=7",     "network.cols=9",
                          "network.jitter=0.2", "activity.pattern=\"uniform\"",
                          "activity.phi=0.4",   "activity.switching=\"frozen\"",
                          "activity.force=0.7", "network.keep=0.9"};
    anet_sim *sim = make_sim(sets, 8);
    const anet_lattice *lat = sim->lat;
    int n = lat->n_nodes;
    /* also an extensile link */
    sim->fa[sim->link_slot[0]] = -0.5;
    const char *kernels[] = {NULL, "portable"};
    double *fx[2], *fy[2];
    for (int k = 0; k < 2; k++) {
        if (kernels[k])
            setenv("ANET_KERNEL", kernels[k], 1);
        anet_forces *fw = anet_forces_alloc(lat, ls);
        fx[k] = calloc(n, sizeof(double));
        fy[k] = calloc(n, sizeof(double));
        anet_forces_apply(fw, sim->x, sim->y, sim->fa, fx[k], fy[k]);
        print_message("kernel %s\n", anet_forces_kernel(fw));
        anet_forces_free(fw);
    }
    unsetenv("ANET_KERNEL");
    int below = 0;
    for (int k = 0; k < lat->n_slots; k++)
        if (lat->km[k] != 0.0 && sim->fa[k] != 0.0)
            below += hypot(sim->x[lat->slot_b[k]] - sim->x[lat->slot_a[k]],
                           sim->y[lat->slot_b[k]] - sim->y[lat->slot_a[k]]) < ls;
    print_message("soft length %g: %d active bonds below it\n", ls, below);
    if (ls > 0.5)
        assert_true(below > 3);
    double sx = 0, sy = 0, h = 1e-6;
    for (int i = 0; i < n; i++) {
        double x0 = sim->x[i], y0 = sim->y[i];
        sim->x[i] = x0 + h;
        double ep = energy_e(lat, sim->x, sim->y, sim->fa, ls);
        sim->x[i] = x0 - h;
        double em = energy_e(lat, sim->x, sim->y, sim->fa, ls);
        sim->x[i] = x0;
        assert_close(fx[0][i], -(ep - em) / (2 * h), 1e-7);
        sim->y[i] = y0 + h;
        ep = energy_e(lat, sim->x, sim->y, sim->fa, ls);
        sim->y[i] = y0 - h;
        em = energy_e(lat, sim->x, sim->y, sim->fa, ls);
        sim->y[i] = y0;
        assert_close(fy[0][i], -(ep - em) / (2 * h), 1e-7);
        /* both kernels agree to rounding */
        assert_close(fx[0][i], fx[1][i], 1e-14);
        assert_close(fy[0][i], fy[1][i], 1e-14);
        sx += fx[0][i];
        sy += fy[0][i];
    }
    assert_close(sx, 0.0, 1e-12);
    assert_close(sy, 0.0, 1e-12);
    /* the split force is F_spring/2 + F_active */
    anet_forces *fw = anet_forces_alloc(lat, ls);
    double *gx = calloc(n, sizeof(double)), *gy = calloc(n, sizeof(double));
    double *hx = calloc(n, sizeof(double)), *hy = calloc(n, sizeof(double));
    double *sxs = calloc(n, sizeof(double)), *sys = calloc(n, sizeof(double));
    anet_forces_apply_split(fw, sim->x, sim->y, sim->fa, gx, gy, hx, hy);
    anet_forces_apply(fw, sim->x, sim->y, NULL, sxs, sys);
    for (int i = 0; i < n; i++) {
        assert_close(gx[i], fx[0][i], 1e-14);
        assert_close(hx[i], fx[0][i] - 0.5 * sxs[i], 1e-13);
        assert_close(hy[i], fy[0][i] - 0.5 * sys[i], 1e-13);
    }
    anet_forces_free(fw);
    free(gx), free(gy), free(hx), free(hy), free(sxs), free(sys);
    for (int k = 0; k < 2; k++)
        free(fx[k]), free(fy[k]);
    free_sim(sim);
}

static void forces_are_minus_the_gradient(void **state)
{
    (void)state;
    forces_match_gradient(1e-9);
    forces_match_gradient(0.9);
}

/* The fused evaluation (row kernel where the CPU has AVX-512) writes the
 * same F, split part and affine output as the portable kernel followed by
 * plain loops, on sheets of every shape class: one row, one column, widths
 * below, at and above a multiple of the vector length, dilution. */
static void fused_evaluation_matches(void **state)
{
    (void)state;
    /* ... and wider than 256 columns: the chunk masks count up to 263 */
    const int sizes[][2] = {{1, 2},   {2, 1},   {3, 3},   {3, 7},  {5, 8},  {6, 9},
                            {7, 17},  {12, 12}, {4, 16},  {5, 13}, {3, 50}, {4, 20},
                            {3, 256}, {2, 263}, {3, 300}, {2, 520}};
    for (size_t c = 0; c < sizeof sizes / sizeof *sizes; c++) {
        char r[32], co[32];
        snprintf(r, sizeof r, "network.rows=%d", sizes[c][0]);
        snprintf(co, sizeof co, "network.cols=%d", sizes[c][1]);
        const char *sets[] = {r,
                              co,
                              "network.jitter=0.2",
                              "activity.pattern=\"uniform\"",
                              "activity.phi=0.5",
                              "activity.switching=\"frozen\"",
                              "activity.force=0.8",
                              "network.keep=0.9"};
        anet_sim *sim = make_sim(sets, 8);
        const anet_lattice *lat = sim->lat;
        int n = lat->n_nodes;
        double *ref[4], *got[6], *g[2];
        for (int k = 0; k < 4; k++)
            ref[k] = calloc(n, sizeof(double));
        for (int k = 0; k < 6; k++)
            got[k] = calloc(n, sizeof(double));
        for (int k = 0; k < 2; k++) {
            g[k] = calloc(n, sizeof(double));
            for (int i = 0; i < n; i++)
                g[k][i] = sin(3.0 * i + k);
        }
        setenv("ANET_KERNEL", "portable", 1);
        /* a soft length above most bonds' lengths: the smooth law's branch */
        anet_forces *port = anet_forces_alloc(lat, 0.9);
        unsetenv("ANET_KERNEL");
        anet_forces *fast = anet_forces_alloc(lat, 0.9);
        for (int springs = 0; springs < 2; springs++) {
            const double *fa = springs ? NULL : sim->fa;
            anet_forces_apply_split(port, sim->x, sim->y, fa, ref[0], ref[1], ref[2], ref[3]);
            anet_forces_out o = {got[0], got[1], got[2], got[3], got[4], got[5],
                                 sim->x, sim->y, g[0],   g[1],   0.3,    -0.7};
            anet_forces_eval(fast, sim->x, sim->y, fa, &o);
            for (int i = 0; i < n; i++) {
                for (int k = 0; k < 4; k++)
                    assert_close(got[k][i], ref[k][i], 1e-13);
                /* the updated positions: 1e-13, or a few ulps of the
                 * position where that is more (beyond 112 b: the widest
                 * sheets reach 520 b) */
                assert_close(got[4][i], sim->x[i] + 0.3 * g[0][i] - 0.7 * ref[0][i],
                             fmax(1e-13, 4 * DBL_EPSILON * fabs(sim->x[i])));
                assert_close(got[5][i], sim->y[i] + 0.3 * g[1][i] - 0.7 * ref[1][i],
                             fmax(1e-13, 4 * DBL_EPSILON * fabs(sim->y[i])));
            }
            /* in place: the output may be the positions themselves (equal to
             * rounding: a few ulps of the position, the fused update being
             * rounded once) */
            double *x2 = malloc(n * sizeof *x2), *y2 = malloc(n * sizeof *y2);
            memcpy(x2, sim->x, n * sizeof *x2);
            memcpy(y2, sim->y, n * sizeof *y2);
            anet_forces_out oi = {.ox = x2, .oy = y2, .bx = x2, .by = y2, .c = 0.01};
            anet_forces_eval(fast, x2, y2, fa, &oi);
            for (int i = 0; i < n; i++) {
                assert_close(x2[i], sim->x[i] + 0.01 * ref[0][i],
                             4 * DBL_EPSILON * fabs(sim->x[i]) + 1e-15);
                assert_close(y2[i], sim->y[i] + 0.01 * ref[1][i],
                             4 * DBL_EPSILON * fabs(sim->y[i]) + 1e-15);
            }
            free(x2);
            free(y2);
        }
        print_message("fused %dx%d: %s kernel\n", sizes[c][0], sizes[c][1],
                      anet_forces_kernel(fast));
        anet_forces_free(port);
        anet_forces_free(fast);
        for (int k = 0; k < 4; k++)
            free(ref[k]);
        for (int k = 0; k < 6; k++)
            free(got[k]);
        free(g[0]);
        free(g[1]);
        free_sim(sim);
    }
}

/* ---- dimer ---- */

/* The explicit methods (those with a stability limit in the stepper
 * table) and what is known of each exactly: its order on a dimer (which
 * does not rotate, so the study's heun is second order there) and the
 * constant c of its amplification factor's error c z^(p+1) per step.
 * explicit_methods_are_the_tables checks the list against the table. */
static const struct {
    const char *name;
    int order;
    double c;
} explicit[] = {
    {"euler", 1, 0.5}, {"heun", 2, 1.0 / 6}, {"heun-full", 2, 1.0 / 6}, {"rk4", 4, 1.0 / 120}};
#define N_EXPLICIT ((int)(sizeof explicit / sizeof *explicit))

static void explicit_methods_are_the_tables(void **state)
{
    (void)state;
    const anet_stepper_type *const *t = anet_stepper_types();
    int k = 0;
    for (int i = 0; t[i] != NULL; i++) {
        if (!(t[i]->stability > 0.0))
            continue;
        assert_true(k < N_EXPLICIT);
        assert_string_equal(t[i]->name, explicit[k].name);
        assert_int_equal(t[i]->order, explicit[k].order);
        k++;
    }
    assert_int_equal(k, N_EXPLICIT);
}

/* A simulation of `base` (n settings) plus method, dt and force. */
static anet_sim *with_method(const char **base, int n, const char *method, double dt, double f)
{
    char m[64], d[64], fs[64];
    snprintf(m, sizeof m, "dynamics.method=\"%s\"", method);
    snprintf(d, sizeof d, "dynamics.dt=%.17g", dt);
    snprintf(fs, sizeof fs, "activity.force=%.17g", f);
    const char *sets[16];
    for (int i = 0; i < n; i++)
        sets[i] = base[i];
    sets[n] = m;
    sets[n + 1] = d;
    sets[n + 2] = fs;
    return make_sim(sets, n + 3);
}

/* One bond of rest length 1 from length L0, active force f ON (frozen): the
 * length obeys dL/dt = -2 (K (L - 1) + f), so
 * L(t) = L* + (L0 - L*) exp(-2 K t), L* = 1 - f/K. */
static double dimer_length(const char *method, double dt, double f, double l0, double t)
{
    const char *sets[] = {"network.rows=1",
                          "network.cols=2",
                          "activity.pattern=\"uniform\"",
                          "activity.phi=1.0",
                          "activity.switching=\"frozen\"",
                          "activity.p_on=1.0"};
    anet_sim *sim = with_method(sets, 6, method, dt, f);
    sim->x[1] = sim->x[0] + l0;
    anet_sim_advance(sim, (int64_t)llround(t / dt));
    double l = hypot(sim->x[1] - sim->x[0], sim->y[1] - sim->y[0]);
    free_sim(sim);
    return l;
}

static void dimer_relaxation(void **state)
{
    (void)state;
    for (int m = 0; m < N_EXPLICIT; m++)
        for (int a = 0; a < 2; a++) {
            double f = a ? 0.4 : 0.0, l0 = 1.5, t = 1.0, ls = 1.0 - f;
            double exact = ls + (l0 - ls) * exp(-2.0 * t);
            double e1 = fabs(dimer_length(explicit[m].name, 0.01, f, l0, t) - exact);
            double e2 = fabs(dimer_length(explicit[m].name, 0.005, f, l0, t) - exact);
            double p = log2(e1 / e2);
            /* leading global error of a one-step method whose amplification
             * factor differs from exp(-z) by c z^(p+1) per step, z = lambda h:
             * |L - L*| c lambda^(p+1) h^p t */
            const double lam = 2.0, hh = 0.01;
            const int order = explicit[m].order;
            double lead = (exact - ls) * explicit[m].c * pow(lam, order + 1) * pow(hh, order) * t;
            print_message("dimer %-9s f=%.1f err(0.01)=%.3e (leading term %.3e) order %.3f\n",
                          explicit[m].name, f, e1, lead, p);
            assert_true(fabs(p - order) < 0.1);
            assert_true(fabs(e1 / lead - 1.0) < 0.05);
        }
}

/* ---- convergence orders on a small sheet with rotating bonds ---- */

/* The 6 x 7 sheet, 35% of its bonds active, jittered so bonds rotate, with
 * the given switching and up to two more settings (NULL: none). */
static anet_sim *sheet_with2(const char *method, double dt, double f, const char *switching,
                             const char *more, const char *more2)
{
    const char *sets[] = {"network.rows=6",
                          "network.cols=7",
                          "network.jitter=0.15",
                          "activity.pattern=\"uniform\"",
                          "activity.phi=0.35",
                          "activity.pattern_seed=3",
                          switching,
                          more,
                          more2};
    return with_method(sets, more == NULL ? 7 : more2 == NULL ? 8 : 9, method, dt, f);
}

static anet_sim *sheet_with(const char *method, double dt, double f, const char *switching,
                            const char *more)
{
    return sheet_with2(method, dt, f, switching, more, NULL);
}

static anet_sim *sheet(const char *method, double dt, double f)
{
    return sheet_with(method, dt, f, "activity.switching=\"frozen\"", NULL);
}

/* RMS distance of sim's nodes after time t from (rx, ry); frees sim. */
static double rms_from(anet_sim *sim, double t, const double *rx, const double *ry)
{
    anet_sim_advance(sim, (int64_t)llround(t / sim->dt));
    double s = 0.0;
    int n = sim->lat->n_nodes;
    for (int i = 0; i < n; i++)
        s += pow(sim->x[i] - rx[i], 2) + pow(sim->y[i] - ry[i], 2);
    free_sim(sim);
    return sqrt(s / n);
}

static double rms_after(const char *method, double dt, double f, const char *law, double t,
                        const double *rx, const double *ry)
{
    return rms_from(sheet_with(method, dt, f, "activity.switching=\"frozen\"", law), t, rx, ry);
}

/* Orders of convergence at t = 1 against a fine RK4 run. With the study's
 * bare law (activity.cutoff = 0: the force is smooth away from L = 0) every
 * method shows its order. With a soft length of 0.4 the bonds of this
 * sheet (lengths near 1 - f = 0.4 for f = 0.6) cross it: the law is C1
 * there (its second derivative jumps), which leaves methods of order <= 2
 * alone and costs rk4 about one order (docs/methods.md). The default soft
 * length (0.01) is far below these bonds. */
static void convergence_orders(void **state)
{
    (void)state;
    const double t = 1.0;
    const char *bare = "activity.cutoff=0.0", *soft = "activity.cutoff=0.4";
    struct {
        const char *method;
        double f, dt, expect;
        const char *law;
    } cases[] = {
        {"euler", 0.6, 0.01, 1.0, bare},
        {"heun-full", 0.6, 0.01, 2.0, bare},
        {"rk4", 0.6, 0.04, 4.0, bare},
        {"heun", 0.0, 0.01, 2.0, bare},
        {"heun", 0.6, 0.01, 1.0, bare},
        {"euler", 0.0, 0.01, 1.0, bare},
        {"heun-full", 0.0, 0.01, 2.0, bare},
        {"rk4", 0.0, 0.04, 4.0, bare},
        {"rkc", 0.6, 0.04, 2.0, bare},
        {"rkc", 0.0, 0.04, 2.0, bare},
        {"backward-euler", 0.6, 0.01, 1.0, bare},
        {"euler", 0.6, 0.01, 1.0, soft},
        {"heun", 0.6, 0.01, 1.0, soft},
        {"heun-full", 0.6, 0.01, 2.0, soft},
        {"rkc", 0.6, 0.04, 2.0, soft},
        {"rk4", 0.6, 0.04, 3.0, soft},
    };
    for (size_t c = 0; c < sizeof cases / sizeof *cases; c++) {
        double f = cases[c].f;
        anet_sim *ref = sheet_with("rk4", 1e-4, f, "activity.switching=\"frozen\"", cases[c].law);
        /* the pattern must have ON links for the active cases */
        if (f > 0)
            assert_true(anet_switching_count_on(ref->sw) > 3);
        anet_sim_advance(ref, (int64_t)llround(t / 1e-4));
        double h = cases[c].dt;
        const char *law = cases[c].law;
        double e1 = rms_after(cases[c].method, h, f, law, t, ref->x, ref->y);
        double e2 = rms_after(cases[c].method, h / 2, f, law, t, ref->x, ref->y);
        double e3 = rms_after(cases[c].method, h / 4, f, law, t, ref->x, ref->y);
        double p = log2(e2 / e3);
        print_message("%-9s f=%.1f %-5s err %.3e %.3e %.3e  order %.3f (%.3f)\n", cases[c].method,
                      f, law == bare ? "bare" : "soft", e1, e2, e3, p, log2(e1 / e2));
        if (!(fabs(p - cases[c].expect) < 0.25))
            fail_msg("%s at f = %g (%s): order %.3f, expected %g +- 0.25", cases[c].method, f,
                     law == bare ? "bare" : "soft", p, cases[c].expect);
        free_sim(ref);
    }
}

/* ---- dynamics.method = "auto" ---- */

/* The 12 x 12 active core of tests/cli/tiny.scene at f = 0.8 (the sheet of
 * the work-precision charts) with switching sw, method m and tolerance tol. */
static anet_sim *auto_sheet(const char *sw, const char *m, double tol, int seed)
{
    char s1[64], s2[64], s3[64], s4[64], s5[64];
    snprintf(s5, sizeof s5, "activity.seed=%d", seed);
    /* without switching in time, an interval long enough for adaptive to
     * choose its own steps */
    snprintf(s4, sizeof s4, "dynamics.dt=%g",
             strcmp(sw, "mean-field") == 0 || strcmp(sw, "frozen") == 0 ? 0.5 : 0.01);
    snprintf(s1, sizeof s1, "activity.switching=\"%s\"", sw);
    snprintf(s2, sizeof s2, "dynamics.method=\"%s\"", m);
    snprintf(s3, sizeof s3, "dynamics.tolerance=%g", tol);
    const char *sets[] = {"network.rows=12",
                          "network.cols=12",
                          "network.jitter=0.01",
                          "activity.pattern=\"core\"",
                          "activity.phi=0.2",
                          "activity.force=0.8",
                          s1,
                          s2,
                          s3,
                          s4,
                          s5,
                          "protocol=( { time = 20.0; } )"};
    return make_sim(sets, 12);
}

/* auto picks by the kind of scene (sim.c, docs/methods.md) and what it
 * picks meets the tolerance: RMS node error at t = 1 against adaptive at
 * 1e-11 stepping onto every switch, on the charts' sheet. */
static void auto_meets_its_tolerance(void **state)
{
    (void)state;
    struct {
        const char *sw;
        double tol;
        const char *want;
    } cases[] = {{"events", 3e-3, "heun"},
                 {"events", 1e-3, "adaptive"},
                 {"events", 1e-6, "adaptive"},
                 {"mean-field", 1e-6, "adaptive"},
                 {"frozen", 1e-4, "adaptive"}};
    /* each for five seeds of the switching: the pick must meet its
     * tolerance on every realisation, not on one */
    for (size_t c = 0; c < sizeof cases / sizeof *cases; c++)
        for (int seed = 1; seed <= 5; seed++) {
            anet_sim *ref = auto_sheet(cases[c].sw, "adaptive", 1e-11, seed);
            anet_sim *a = auto_sheet(cases[c].sw, "auto", cases[c].tol, seed);
            assert_string_equal(anet_stepper_type_of(a->stepper)->name, cases[c].want);
            assert_true(strlen(a->auto_reason) > 40);
            int64_t steps = anet_sim_time_to_step(a, 1.0);
            anet_sim_advance(ref, steps);
            double err = rms_from(a, 1.0, ref->x, ref->y);
            print_message("auto, %-10s tolerance %g, seed %d: %s, error at t = 1 %.3g\n",
                          cases[c].sw, cases[c].tol, seed, cases[c].want, err);
            if (!(err <= cases[c].tol))
                fail_msg("auto with %s switching at tolerance %g (%s), seed %d: error %.3g",
                         cases[c].sw, cases[c].tol, cases[c].want, seed, err);
            free_sim(ref);
        }
    /* the study's 50 x 50 core at f = 2 with events switching (the 50 x 50
     * chart's sheet): auto's bound 0.3 f dt = 6e-3 at dt = 0.01; at 1e-2 a
     * fixed step, rkc rather than heun, as f = 2 folds the core below the
     * default soft length, beyond heun's limit once folded; at 3e-3,
     * adaptive */
    const double tols50[] = {1e-2, 3e-3};
    const char *want50[] = {"rkc", "adaptive"};
    for (int c = 0; c < 2; c++) {
        char tl[64];
        const char *big[] = {"network.rows=50",
                             "network.cols=50",
                             "activity.pattern=\"core\"",
                             "activity.phi=0.202",
                             "activity.switching=\"events\"",
                             "protocol=( { force = 2.0; time = 20.0; } )",
                             "dynamics.method=\"adaptive\"",
                             "dynamics.tolerance=1e-11",
                             NULL,
                             NULL};
        anet_sim *ref = make_sim(big, 8);
        snprintf(tl, sizeof tl, "dynamics.tolerance=%g", tols50[c]);
        big[6] = "dynamics.method=\"auto\"";
        big[7] = tl;
        anet_sim *a = make_sim(big, 8);
        assert_string_equal(anet_stepper_type_of(a->stepper)->name, want50[c]);
        anet_sim_advance(ref, anet_sim_time_to_step(a, 1.0));
        double err = rms_from(a, 1.0, ref->x, ref->y);
        print_message("auto, 50 x 50 events f = 2, tolerance %g: %s, error at t = 1 %.3g\n",
                      tols50[c], want50[c], err);
        assert_true(err <= tols50[c]);
        free_sim(ref);
    }
    /* telegraph: the study's heun within its limit; rkc when the bare law's
     * folding bonds put heun's limit below dt */
    anet_sim *t = auto_sheet("telegraph", "auto", 1e-6, 1);
    assert_string_equal(anet_stepper_type_of(t->stepper)->name, "heun");
    assert_non_null(strstr(t->auto_reason, "first order in dt"));
    free_sim(t);
    const char *bare[] = {"network.rows=12",
                          "network.cols=12",
                          "activity.pattern=\"core\"",
                          "activity.force=2.0",
                          "activity.cutoff=1e-9",
                          "dynamics.method=\"auto\"",
                          "protocol=( { time = 20.0; } )"};
    t = make_sim(bare, 7);
    assert_string_equal(anet_stepper_type_of(t->stepper)->name, "rkc");
    assert_non_null(strstr(t->auto_reason, "beyond 0.95 of heun's limit"));
    free_sim(t);
    /* a steady-state protocol with telegraph switching and a soft length
     * of 0.4: rkc at dt = 0.2; with the default soft length the rule does
     * not apply (rkc at 0.2 is dearer than heun there) */
    const char *steady[] = {"network.rows=12", "network.cols=12", "dynamics.method=\"auto\"",
                            "protocol=( { force = [0.5, 1.0]; time = 1000.0; average_from = "
                            "900.0; } )",
                            "activity.cutoff=0.4"};
    t = make_sim(steady, 5);
    assert_string_equal(anet_stepper_type_of(t->stepper)->name, "rkc");
    assert_true(t->dt == 0.2);
    assert_non_null(strstr(t->auto_reason, "steady-state protocol"));
    free_sim(t);
    t = make_sim(steady, 4);
    assert_true(t->dt == 0.01);
    assert_null(strstr(t->auto_reason, "steady-state protocol"));
    free_sim(t);
    /* a method named in the scene is never replaced */
    t = auto_sheet("telegraph", "rk4", 1e-6, 1);
    assert_string_equal(anet_stepper_type_of(t->stepper)->name, "rk4");
    assert_string_equal(t->auto_reason, "");
    free_sim(t);
}

/* ---- uniform contraction ---- */

static void uniform_contraction(void **state)
{
    (void)state;
    const double pf[][2] = {{0.5, 0.4}, {0.3, 2.0}, {0.5, -0.3}};
    for (int c = 0; c < 3; c++) {
        char p[64], f[64];
        snprintf(p, sizeof p, "activity.p_on=%g", pf[c][0]);
        snprintf(f, sizeof f, "activity.force=%g", pf[c][1]);
        const char *sets[] = {"network.rows=8",
                              "network.cols=8",
                              "activity.pattern=\"uniform\"",
                              "activity.phi=1.0",
                              "activity.switching=\"mean-field\"",
                              "dynamics.dt=0.05",
                              p,
                              f};
        anet_sim *sim = make_sim(sets, 8);
        assert_int_equal(sim->n_links, sim->lat->n_bonds);
        double rg0 = anet_sim_rg(sim);
        anet_sim_advance(sim, 10000);
        double scale = 1.0 - pf[c][0] * pf[c][1];
        assert_close(anet_sim_rg(sim), rg0 * scale, 1e-9 * rg0);
        /* every bond at length 1 - P f / K */
        assert_bonds_at(sim, scale, 1e-9);
        free_sim(sim);
    }
}

/* ---- conservation ---- */

static void centre_of_mass_does_not_drift(void **state)
{
    (void)state;
    for (int m = 0; m < N_EXPLICIT; m++) {
        char me[64];
        snprintf(me, sizeof me, "dynamics.method=\"%s\"", explicit[m].name);
        const char *sets[] = {"network.rows=12", "network.cols=12", "activity.force=3.0",
                              "network.jitter=0.05", me};
        anet_sim *sim = make_sim(sets, 5);
        int n = sim->lat->n_nodes;
        double cx0 = 0, cy0 = 0, cx = 0, cy = 0;
        for (int i = 0; i < n; i++)
            cx0 += sim->x[i], cy0 += sim->y[i];
        anet_sim_advance(sim, 3000);
        for (int i = 0; i < n; i++)
            cx += sim->x[i], cy += sim->y[i];
        assert_close(cx / n, cx0 / n, 1e-12);
        assert_close(cy / n, cy0 / n, 1e-12);
        assert_true(anet_switching_step(sim->sw) == 3000);
        free_sim(sim);
    }
}

/* ---- zero-length bonds and the soft length ---- */

/* One active bond (a 1 x 2 sheet) with force f and up to four more
 * settings (NULL ends them), stepped by the study's heun at dt = 0.01. */
static anet_sim *one_bond(double f, const char *a, const char *b, const char *c, const char *d)
{
    char fs[48];
    snprintf(fs, sizeof fs, "activity.force=%g", f);
    const char *sets[9] = {"network.rows=1", "network.cols=2", "activity.pattern=\"uniform\"",
                           "activity.phi=1.0", fs};
    const char *more[4] = {a, b, c, d};
    int n = 5;
    for (int k = 0; k < 4 && more[k] != NULL; k++)
        sets[n++] = more[k];
    return make_sim(sets, n);
}

/* An isolated active bond, ON for good, with force f and soft length ls
 * (NULL: the default). */
static anet_sim *active_dimer(double f, const char *law)
{
    return one_bond(f, "activity.switching=\"frozen\"", "activity.p_on=1.0", law, NULL);
}

/* Steps the dimer `steps` steps from its current state; returns the final
 * length, and counts the steps in which the bond vector reversed
 * (d . d_prev < 0) and those in which its length rose. */
static double dimer_steps(anet_sim *sim, int steps, int *reversals, int *rises)
{
    *reversals = *rises = 0;
    double dx = sim->x[1] - sim->x[0], dy = sim->y[1] - sim->y[0], l = hypot(dx, dy);
    for (int k = 0; k < steps; k++) {
        anet_sim_advance(sim, sim->step + 1);
        double ex = sim->x[1] - sim->x[0], ey = sim->y[1] - sim->y[0], m = hypot(ex, ey);
        assert_true(isfinite(m));
        *reversals += ex * dx + ey * dy < 0.0;
        *rises += m > l;
        dx = ex, dy = ey, l = m;
    }
    return l;
}

/* Puts the dimer at length 1, tilted. */
static void dimer_stretch(anet_sim *sim)
{
    sim->x[1] = sim->x[0] + 0.6;
    sim->y[1] = sim->y[0] + 0.8;
}

/* Both ends on one point: the force is defined (zero) and the bond stays, for
 * the bare law and the soft one. With the bare law (cutoff 0) f = 2 K b
 * pulls the bond through zero length and it chatters: its direction flips
 * in half the steps, bounded by one step's travel. With a soft length of
 * 0.4 (whose stiffness heun at dt = 0.01 follows), f = 6 (the study's largest) brings it
 * monotonically, without a single reversal, to the length L* where f s(L*) = K (1 - L*), found here
 * by bisection on the law written in this file; the stiffness there keeps
 * heun stable at dt = 0.01: 2 (K + f s'(L*)) dt < 2. */
static void zero_length_active_bond(void **state)
{
    (void)state;
    const char *laws[] = {"activity.cutoff=0.0", NULL};
    for (int c = 0; c < 2; c++) {
        anet_sim *sim = active_dimer(2.0, laws[c]);
        sim->x[1] = sim->x[0];
        sim->y[1] = sim->y[0];
        double fx[2], fy[2];
        anet_forces_apply(anet_stepper_forces(sim->stepper), sim->x, sim->y, sim->fa, fx, fy);
        for (int i = 0; i < 2; i++)
            assert_true(fx[i] == 0.0 && fy[i] == 0.0);
        anet_sim_advance(sim, 100);
        assert_true(sim->x[1] == sim->x[0] && sim->y[1] == sim->y[0]);
        free_sim(sim);
    }

    int rev = 0, rises = 0;
    anet_sim *bare = active_dimer(2.0, "activity.cutoff=0.0");
    dimer_stretch(bare);
    dimer_steps(bare, 300, &rev, &rises); /* collapses within about 60 steps */
    double lb = dimer_steps(bare, 100, &rev, &rises);
    print_message("bare law, f = 2: %d reversals in 100 steps after the collapse, final L %.3g\n",
                  rev, lb);
    assert_true(rev >= 40); /* chatters about zero length: flips every other step */
    assert_true(lb <= 2.0 * bare->dt * (2.0 + 1.0) + 1e-12);
    free_sim(bare);

    anet_sim *soft = active_dimer(6.0, "activity.cutoff=0.4");
    const double ls = soft->scene->activity.cutoff, f = 6.0;
    double lo = 0.0, hi = ls; /* f s(L) - (1 - L) rises from -1 at 0 to f - 1 + ls at ls */
    for (int k = 0; k < 200; k++) {
        double mid = 0.5 * (lo + hi), x = mid / ls;
        if (f * (3 * x * x - 2 * x * x * x) - (1.0 - mid) > 0.0)
            hi = mid;
        else
            lo = mid;
    }
    double lstar = 0.5 * (lo + hi), xs = lstar / ls;
    double stiff = 2.0 * (1.0 + f * 6.0 * xs * (1.0 - xs) / ls);
    dimer_stretch(soft);
    double l = dimer_steps(soft, 3000, &rev, &rises);
    print_message("soft length %g, f = 6: L* = %.9f, final %.9f, %d reversals, %d rises; "
                  "stiffness x dt = %.3f\n",
                  ls, lstar, l, rev, rises, stiff * soft->dt);
    assert_int_equal(rev, 0);
    assert_int_equal(rises, 0);
    assert_true(fabs(l - lstar) < 1e-9);
    assert_true(stiff * soft->dt < 2.0);
    assert_true(fabs(anet_bond_equilibrium(f, ls) - lstar) < 1e-12);
    assert_true(anet_bond_equilibrium(2.0, 0.0) == 0.0);              /* the bare law collapses */
    assert_true(fabs(anet_bond_equilibrium(0.5, 0.0) - 0.5) < 1e-12); /* K (1 - L) = f */
    /* the fold's stiffness: none below K b - ls, none bounded for the bare
     * law, the fit 6 + 10 f^1.08 / ls^0.74 otherwise */
    assert_true(anet_sim_fold_lambda(0.9, 0.05) == 0.0);
    assert_true(isinf(anet_sim_fold_lambda(2.0, 0.0)));
    assert_true(fabs(anet_sim_fold_lambda(3.0, 0.01) -
                     (6.0 + 10.0 * pow(3.0, 1.08) / pow(0.01, 0.74))) < 1e-9);
    free_sim(soft);
}

/* RMS distance between a's and b's nodes after the rotation about the
 * centroid that best aligns a with b: the relaxed free sheet is only
 * defined up to a rigid rotation (a zero mode each method's rounding of the
 * path turns a little), and both keep the centroid. */
static double rms_rigid(const anet_sim *a, const anet_sim *b)
{
    int nn = a->lat->n_nodes;
    double cx = 0, cy = 0, rx = 0, ry = 0;
    for (int i = 0; i < nn; i++) {
        cx += a->x[i] / nn;
        cy += a->y[i] / nn;
        rx += b->x[i] / nn;
        ry += b->y[i] / nn;
    }
    double sc = 0.0, ss = 0.0;
    for (int i = 0; i < nn; i++) {
        double ax = a->x[i] - cx, ay = a->y[i] - cy, bx = b->x[i] - rx, by = b->y[i] - ry;
        sc += ax * bx + ay * by;
        ss += ax * by - ay * bx;
    }
    double th = atan2(ss, sc), c = cos(th), sn = sin(th), s2 = 0.0;
    for (int i = 0; i < nn; i++) {
        double ax = a->x[i] - cx, ay = a->y[i] - cy;
        s2 += pow(c * ax - sn * ay - (b->x[i] - rx), 2) + pow(sn * ax + c * ay - (b->y[i] - ry), 2);
    }
    return sqrt(s2 / nn);
}

/* Advances sim by `steps` steps one at a time, asserting the spring energy
 * never rises (springs alone: the flow is its gradient flow); returns the
 * last energy. */
static double advance_downhill(anet_sim *sim, int64_t steps)
{
    double e_prev = anet_obs_energy(sim->lat, sim->x, sim->y);
    for (int64_t k = 0; k < steps; k++) {
        anet_sim_advance(sim, sim->step + 1);
        double e = anet_obs_energy(sim->lat, sim->x, sim->y);
        assert_true(e <= e_prev * (1.0 + 1e-12) + 1e-300);
        e_prev = e;
    }
    return e_prev;
}

/* ---- rkc: stable far beyond the explicit methods' limit ---- */

/* The stability interval of the damped Chebyshev stages grows as about
 * 0.65 s^2 (for s = 1 it is Euler's 2) and the stage count chosen is the
 * fewest that holds h rho. */
static void rkc_stages_and_interval(void **state)
{
    (void)state;
    assert_close(anet_rkc_beta(1), 2.0, 1e-15);
    for (int s = 2; s <= 200; s++) {
        double b = anet_rkc_beta(s);
        if (s > 2) /* two damped stages reach a hair less than Euler's 2 */
            assert_true(b > anet_rkc_beta(s - 1));
        /* beta(s) ~ (2/3)(s^2 - 1)(1 - 2 eps/15), eps = 2/13 */
        assert_close(b / ((2.0 / 3.0) * ((double)s * s - 1.0)), 1.0 - 4.0 / 195.0, 0.02);
        assert_int_equal(anet_rkc_stages(b), s);
        assert_int_equal(anet_rkc_stages(b * 1.0001), s + 1);
    }
    assert_int_equal(anet_rkc_stages(0.0), 2);
}

/* A jittered 12 x 12 sheet of springs relaxing: Heun at 1.05 times its
 * predicted limit 2 / lambda_max (of the relaxed sheet, where it spends its
 * time) is far from the true sheet within 40 time units; RKC at 10 times
 * that limit lowers the energy at every step (the dynamics is its gradient
 * flow) and after 400 time units ends within 1% of the relaxation's
 * distance from where a fine RK4 run ends. (RKC damps its stiffest modes
 * only by a factor of about 0.95 a step, so the jitter's fast modes take
 * tens of its steps to die out: stable, but slow to forget a rough start.)
 * The Gershgorin bound RKC uses is never below lambda_max. */
static void rkc_stable_beyond_heun(void **state)
{
    (void)state;
    const char *base[] = {"network.rows=12", "network.cols=12", "network.jitter=0.2",
                          "activity.phi=0.0"};
    anet_sim *probe = with_method(base, 4, "heun", 0.01, 0.0);
    double lam = 0.0;
    assert_int_equal(
        anet_hessian_lambda_max(probe->lat, probe->x, probe->y, NULL, 1e-9, 0, 1e-8, &lam),
        ANET_OK);
    double *work = malloc((size_t)probe->lat->n_nodes * sizeof *work);
    double bound = anet_hessian_gershgorin(probe->lat, probe->x, probe->y, NULL, 1e-9, work);
    print_message("lambda_max %.6f, Gershgorin bound %.6f\n", lam, bound);
    assert_true(bound >= lam);
    assert_true(bound <= 2.5 * lam);
    free(work);
    free_sim(probe);
    const double t = 400.0;

    anet_sim *ref = with_method(base, 4, "rk4", 0.05, 0.0);
    anet_sim_advance(ref, (int64_t)llround(t / 0.05));
    double lam_end = 0.0;
    assert_int_equal(
        anet_hessian_lambda_max(ref->lat, ref->x, ref->y, NULL, 1e-9, 0, 1e-8, &lam_end), ANET_OK);
    print_message("lambda_max at the end %.6f\n", lam_end);
    const double dt_limit = 2.0 / lam_end;

    anet_sim *heun = with_method(base, 4, "heun", 1.05 * dt_limit, 0.0);
    int64_t steps = (int64_t)llround(40.0 / (1.05 * dt_limit));
    anet_sim_advance(heun, steps);
    double worst = 0.0;
    for (int i = 0; i < heun->lat->n_nodes; i++)
        worst = fmax(worst, isfinite(heun->x[i]) ? fabs(heun->x[i] - ref->x[i]) : INFINITY);
    print_message("heun at 1.05 x its limit: largest |x - x_ref| %.3g after %lld steps\n", worst,
                  (long long)steps);
    assert_true(worst > 0.1); /* wrong: stable methods end within 1e-3 */

    double dt = 10.0 * fmin(dt_limit, 2.0 / lam);
    anet_sim *rkc = with_method(base, 4, "rkc", dt, 0.0);
    double moved = 0.0; /* how far the relaxation takes the sheet */
    for (int i = 0; i < rkc->lat->n_nodes; i++)
        moved += pow(rkc->x[i] - ref->x[i], 2) + pow(rkc->y[i] - ref->y[i], 2);
    moved = sqrt(moved / rkc->lat->n_nodes);
    steps = (int64_t)llround(t / dt);
    double e_prev = advance_downhill(rkc, steps);
    double rms = rms_rigid(rkc, ref);
    anet_stepper_counters cnt;
    anet_stepper_get_counters(rkc->stepper, &cnt);
    print_message("rkc at 10 x heun's limit (dt %.3f, %d stages, %.1f force evaluations a step): "
                  "rms from rk4 %.3g of the %.3g the relaxation moves, energy %.3g\n",
                  dt, cnt.rkc_stages, (double)anet_stepper_force_evals(rkc->stepper) / steps, rms,
                  moved, e_prev);
    assert_true(rms < 0.01 * moved);
    free_sim(rkc);
    free_sim(heun);
    free_sim(ref);
}

/* ---- events switching: one realisation for every dt ---- */

/* With activity.switching = "events" every dt sees the same switching
 * times, so trajectories converge as dt shrinks. Applying each switch at
 * the next step boundary moves it by up to dt, an O(dt) error whatever the
 * method's order: rk4 and heun-full both converge at order 1 here, against
 * rk4 at dt = 1e-4 (same realisation). */
static anet_sim *events_sheet(const char *method, double dt)
{
    return sheet_with(method, dt, 0.6, "activity.switching=\"events\"", "activity.tau=0.2");
}

static void events_convergence(void **state)
{
    (void)state;
    anet_sim *ref = events_sheet("rk4", 1e-4);
    anet_sim_advance(ref, 10000);
    const char *methods2[] = {"rk4", "heun-full"};
    for (int m = 0; m < 2; m++) {
        double e[3];
        for (int k = 0; k < 3; k++)
            e[k] = rms_from(events_sheet(methods2[m], 0.02 / (1 << k)), 1.0, ref->x, ref->y);
        double p = log2(e[1] / e[2]);
        print_message("events, %-9s err %.3e %.3e %.3e  order %.3f (%.3f)\n", methods2[m], e[0],
                      e[1], e[2], p, log2(e[0] / e[1]));
        assert_true(p > 0.7 && p < 1.4);
    }
    free_sim(ref);
}

/* ---- the stochastic steady state against linear response ---- */

/* A 12 x 12 sheet whose bonds are all active, each switching ON and OFF
 * (telegraph, P = 0.5, tau = 1) with a small force f. To first order in f
 * the springs respond linearly, so the time-averaged sheet is the sheet
 * under the mean force P f on every bond: uniform contraction, every bond
 * at 1 - P f / K, Rg = (1 - P f) Rg0 (Rg0 of the flat sheet, in closed form
 * here). What is left is of second order: about -3e-3 b at f = 0.1 (five
 * seeds here, +- 2.7e-3), so 1.3e-4 at f = 0.02, under the 2e-4 allowed.
 * Five seeds' time averages, after the free sheet's slow modes have
 * relaxed (t = 20 is not enough: it leaves <Rg> 1.7e-3 b too large), must
 * meet (1 - P f) Rg0 within their 95 % interval plus 2e-4 b. */
#define F_LIN   0.02
#define WARM    20000 /* t = 200; from t = 500 <Rg> moves by 2e-5 */
#define SAMPLES 2000  /* t = 200 .. 400 */
static void uniform_steady_state_is_linear_response(void **state)
{
    (void)state;
    const int rows = 12, cols = 12, n = rows * cols;
    double sx = 0, sy = 0, sxx = 0;
    for (int j = 0; j < rows; j++)
        for (int i = 0; i < cols; i++) {
            double x = i + 0.5 * (j % 2), y = j * sqrt(3.0) / 2.0;
            sx += x;
            sy += y;
            sxx += x * x + y * y;
        }
    const double rg0 = sqrt(sxx / n - (sx / n) * (sx / n) - (sy / n) * (sy / n));
    const double want = (1.0 - 0.5 * F_LIN) * rg0;
    double avg[5];
    for (int seed = 1; seed <= 5; seed++) {
        char ss[64];
        snprintf(ss, sizeof ss, "activity.seed=%d", seed);
        const char *base[] = {"network.rows=12",
                              "network.cols=12",
                              "activity.pattern=\"uniform\"",
                              "activity.phi=1.0",
                              "activity.p_on=0.5",
                              "activity.tau=1.0",
                              "activity.switching=\"telegraph\"",
                              ss};
        anet_sim *sim = with_method(base, 8, "heun", 0.01, F_LIN);
        anet_sim_advance(sim, WARM); /* many relaxation times */
        double sum = 0.0;
        int k = 0;
        for (; k < SAMPLES; k++) { /* every 0.1 */
            anet_sim_advance(sim, sim->step + 10);
            double rg;
            anet_obs_rg(n, sim->x, sim->y, NULL, &rg, NULL, NULL);
            sum += rg;
        }
        avg[seed - 1] = sum / k;
        free_sim(sim);
    }
    double mean, half;
    anet_stats_ci95(avg, 5, &mean, &half);
    print_message("uniform, all active, f = %g, P = 0.5: <Rg> %.6f +- %.6f (5 seeds) against "
                  "(1 - P f) Rg0 = %.6f (Rg0 %.6f)\n",
                  F_LIN, mean, half, want, rg0);
    assert_true(fabs(mean - want) <= half + 2e-4);
}

/* One active bond (a 1 x 2 sheet) switching ON and OFF (telegraph, P = 0.5,
 * tau = 1) with force f. While its length stays above the soft length its
 * equation is linear, dL/dt = -2 (K (L - 1) + f s), s the 0/1 state, so
 * its time average is exactly the mean field's 1 - P f / K. Where the ON
 * state would pull it through zero (f > K), the soft law weakens the pull
 * (f s(L) with s(L) <= 1), so the true length stays above the linear one
 * at every instant and its average above 1 - P f / K: the mean field must
 * disagree. At f = 0.5 (ON target 0.5) the average must meet 0.75 within
 * five seeds' 95 % interval; at f = 1.5 (ON target -0.5) it must exceed
 * the mean field's 0.25 by more than the interval. */
static double dimer_mean_length(double f, int seed, double t_end)
{
    char ss[48];
    snprintf(ss, sizeof ss, "activity.seed=%d", seed);
    anet_sim *sim = one_bond(f, "activity.switching=\"telegraph\"", "activity.p_on=0.5",
                             "activity.tau=1.0", ss);
    anet_sim_advance(sim, 1000); /* t = 10 */
    double sum = 0.0;
    long k = 0;
    for (; k < (long)(t_end * 100); k++) { /* every step */
        anet_sim_advance(sim, sim->step + 1);
        sum += hypot(sim->x[1] - sim->x[0], sim->y[1] - sim->y[0]);
    }
    free_sim(sim);
    return sum / k;
}

static void dimer_mean_field_agrees_where_linear(void **state)
{
    (void)state;
    const double forces[] = {0.5, 1.5};
    for (int c = 0; c < 2; c++) {
        double avg[5], mean, half;
        for (int seed = 1; seed <= 5; seed++)
            avg[seed - 1] = dimer_mean_length(forces[c], seed, 2000.0);
        anet_stats_ci95(avg, 5, &mean, &half);
        double mf = 1.0 - 0.5 * forces[c];
        print_message("dimer, telegraph P = 0.5, f = %g: <L> %.5f +- %.5f (5 seeds), mean field "
                      "%.5f\n",
                      forces[c], mean, half, mf);
        if (c == 0)
            assert_true(fabs(mean - mf) <= half);
        else
            assert_true(mean - mf > half);
    }
}

/* ---- relax: FIRE to the mean-field steady state ---- */

/* Largest |bond length - L| over the kept bonds. */
static double bond_error(const anet_sim *sim, double len)
{
    const anet_lattice *lat = sim->lat;
    double worst = 0.0;
    for (int s = 0; s < lat->n_slots; s++)
        if (lat->km[s] > 0)
            worst = fmax(worst, fabs(hypot(sim->x[lat->slot_b[s]] - sim->x[lat->slot_a[s]],
                                           sim->y[lat->slot_b[s]] - sim->y[lat->slot_a[s]]) -
                                     len));
    return worst;
}

/* Steps until every bond is within tol of len (at most max). */
static int64_t steps_to(anet_sim *sim, double len, double tol, int64_t max)
{
    while (sim->step < max && !(bond_error(sim, len) < tol))
        anet_sim_advance(sim, sim->step + 1);
    return sim->step;
}

/* Uniform contraction (every bond active, mean-field P f): the exact steady
 * state has every bond at 1 - P f. relax reaches it to 1e-9 in a fraction
 * of the force evaluations Heun needs at its own largest stable step (a
 * count, not a timing); an active core in mean field: relax and a long
 * Heun run settle in the same sheet (Rg to 1e-7). relax refuses the
 * switching laws that change the energy in time. */
static void relax_finds_the_steady_state(void **state)
{
    (void)state;
    const char *sets[] = {"network.rows=8",
                          "network.cols=8",
                          "activity.pattern=\"uniform\"",
                          "activity.phi=1.0",
                          "activity.switching=\"mean-field\"",
                          "activity.p_on=0.5",
                          "network.jitter=0.05"};
    const double len = 1.0 - 0.5 * 0.4;
    anet_sim *h = with_method(sets, 7, "heun", 0.1, 0.4); /* below its limit 2/lambda ~ 0.33 */
    anet_sim *r = with_method(sets, 7, "relax", 0.1, 0.4);
    int64_t nh = steps_to(h, len, 1e-9, 200000), nr = steps_to(r, len, 1e-9, 200000);
    print_message("uniform contraction to 1e-9: heun (dt 0.1) %lld force evaluations, relax %lld\n",
                  (long long)anet_stepper_force_evals(h->stepper),
                  (long long)anet_stepper_force_evals(r->stepper));
    assert_true(bond_error(h, len) < 1e-9);
    assert_true(bond_error(r, len) < 1e-9);
    assert_true(anet_stepper_force_evals(r->stepper) * 3 < anet_stepper_force_evals(h->stepper));
    (void)nh;
    (void)nr;
    free_sim(h);
    free_sim(r);

    const char *core[] = {"network.rows=12", "network.cols=12", "activity.pattern=\"core\"",
                          "activity.phi=0.25", "activity.switching=\"mean-field\""};
    anet_sim *hc = with_method(core, 5, "heun", 0.05, 0.8);
    anet_sim *rc = with_method(core, 5, "relax", 0.05, 0.8);
    anet_sim_advance(hc, 40000); /* t = 2000: deep in steady state */
    anet_sim_advance(rc, 4000);
    print_message("active core, mean field: Rg heun (t = 2000) %.12f, relax (4000 iterations) "
                  "%.12f\n",
                  anet_sim_rg(hc), anet_sim_rg(rc));
    assert_close(anet_sim_rg(rc), anet_sim_rg(hc), 1e-7);
    free_sim(hc);
    free_sim(rc);
}

/* ---- where explicit methods fail ---- */

/* On the jittered 12 x 12 sheet of springs, each explicit method with a
 * limit c / lambda_max (euler, heun, heun-full: c = 2; rk4: 2.785) run at
 * 0.95 times its limit lowers E = H at every one of 300 steps; at 1.05 times
 * it, E rises within them (the stiffest mode grows). lambda_max moves a
 * little as the sheet relaxes (6.10 at the start, 5.89 at rest), so "below"
 * uses the start's, "above" the relaxed sheet's. */
/* Method `name` from sim's state: 300 steps at 0.95 c / lam_below never
 * raise E (and lower it), 300 at 1.05 c / lam_above do. */
static void expect_limit(const anet_sim *sim, const char *name, double lam_below, double lam_above,
                         const char *what)
{
    const anet_stepper_type *t = anet_stepper_lookup(name);
    assert_non_null(t);
    anet_stability_probe below, above;
    anet_error err;
    anet_error_reset(&err);
    assert_int_equal(
        anet_stability_run(sim, name, 0.95 * t->stability / lam_below, 300, &below, &err), ANET_OK);
    assert_int_equal(
        anet_stability_run(sim, name, 1.05 * t->stability / lam_above, 300, &above, &err), ANET_OK);
    print_message("%s, %-9s limit %.4f: at 0.95x E %.4g -> %.4g, %s; at 1.05x E rises first at "
                  "step %d (by %.3g)\n",
                  what, name, t->stability / lam_below, below.e0, below.e_end,
                  below.rose ? "RISES" : "never rising", above.first_step, above.max_rise);
    assert_false(below.rose);
    assert_true(below.finite);
    assert_true(below.e_end < below.e0);
    assert_true(above.rose);
}

static void explicit_methods_fail_just_beyond_their_limit(void **state)
{
    (void)state;
    const char *base[] = {"network.rows=12", "network.cols=12", "network.jitter=0.2",
                          "activity.phi=0.0"};
    anet_sim *sim = with_method(base, 4, "heun", 0.01, 0.0);
    double lam0 = 0.0, lam1 = 0.0;
    assert_int_equal(anet_hessian_lambda_max(sim->lat, sim->x, sim->y, NULL, 1e-9, 0, 1e-8, &lam0),
                     ANET_OK);
    anet_sim *rest = with_method(base, 4, "rk4", 0.05, 0.0);
    anet_sim_advance(rest, 2000);
    assert_int_equal(
        anet_hessian_lambda_max(rest->lat, rest->x, rest->y, NULL, 1e-9, 0, 1e-8, &lam1), ANET_OK);
    free_sim(rest);
    for (int m = 0; m < N_EXPLICIT; m++)
        expect_limit(sim, explicit[m].name, lam0, lam1, "springs");
    free_sim(sim);

    /* With frozen ON active links (E = H + f sum |r_i - r_j|, its Hessian
     * carrying the transverse f / L) for the methods whose stages all see
     * the active force (the study's heun takes it once, from the start of
     * the step, so its amplification is not the polynomial of c). */
    /* the bare law (cutoff 0): with f = 0.6 the bonds contract towards 0.4,
     * into the default soft length, whose stiffening moves lambda_max away
     * from the start's value within the 300 steps */
    sim =
        sheet_with("heun-full", 0.01, 0.6, "activity.switching=\"frozen\"", "activity.cutoff=0.0");
    assert_int_equal(anet_hessian_lambda_max(sim->lat, sim->x, sim->y, sim->fa,
                                             sim->scene->activity.cutoff, 0, 1e-8, &lam0),
                     ANET_OK);
    for (int m = 0; m < N_EXPLICIT; m++)
        if (strcmp(explicit[m].name, "heun") != 0)
            expect_limit(sim, explicit[m].name, lam0, lam0, "active");
    free_sim(sim);
}

/* ---- backward-euler: stable at any dt ---- */

/* The jittered 12 x 12 sheet of springs relaxing with backward Euler at
 * 100 times the explicit limit 2 / lambda_max: E falls at every step (the
 * implicit step is the minimiser of E + |r - r0|^2 / (2 dt), so it cannot
 * rise), and after 400 time units the sheet is where a fine RK4 run puts it
 * (after removing the rigid rotation of the free sheet). */
static void backward_euler_stable_at_any_dt(void **state)
{
    (void)state;
    const char *base[] = {"network.rows=12", "network.cols=12", "network.jitter=0.2",
                          "activity.phi=0.0"};
    anet_sim *ref = with_method(base, 4, "rk4", 0.05, 0.0);
    anet_sim_advance(ref, 8000);
    anet_sim *probe = with_method(base, 4, "rk4", 0.05, 0.0);
    double lam = 0.0;
    assert_int_equal(
        anet_hessian_lambda_max(probe->lat, probe->x, probe->y, NULL, 1e-9, 0, 1e-8, &lam),
        ANET_OK);
    free_sim(probe);
    double dt = 100.0 * 2.0 / lam;
    anet_sim *be = with_method(base, 4, "backward-euler", dt, 0.0);
    int64_t steps = (int64_t)llround(400.0 / dt);
    double e_prev = advance_downhill(be, steps);
    double rms = rms_rigid(be, ref);
    print_message("backward-euler at 100 x the explicit limit (dt %.2f, %lld steps, %.1f force "
                  "evaluations and Hessian products a step): rms from rk4 %.3g, energy %.3g\n",
                  dt, (long long)steps, (double)anet_stepper_force_evals(be->stepper) / steps, rms,
                  e_prev);
    assert_true(rms < 1e-3);
    free_sim(be);
    free_sim(ref);
}

/* ---- adaptive: error control, stepping onto the switching times ---- */

/* With events switching the adaptive method integrates each piece between
 * switching times, so at a tight tolerance it is the continuous process's
 * trajectory: fixed-step rk4, which applies switches at its step
 * boundaries, converges to it at first order (its error falls 10 times
 * per 10 times smaller dt). The adaptive method's own error stays within
 * its tolerance (here the switches keep its steps short); with frozen
 * states it follows the tolerance. */
static anet_sim *adaptive_sheet(const char *method, double dt, double tol)
{
    char t[64];
    snprintf(t, sizeof t, "dynamics.tolerance=%g", tol);
    return sheet_with2(method, dt, 0.6, "activity.switching=\"events\"", "activity.tau=0.2", t);
}

static void adaptive_steps_onto_switches(void **state)
{
    (void)state;
    anet_sim *exact = adaptive_sheet("adaptive", 0.05, 1e-11);
    anet_sim_advance(exact, 20); /* t = 1 */
    anet_stepper_counters ec;
    anet_stepper_get_counters(exact->stepper, &ec);
    assert_int_equal(ec.ode_failures, 0);
    double e3 = rms_from(events_sheet("rk4", 1e-3), 1.0, exact->x, exact->y);
    double e4 = rms_from(events_sheet("rk4", 1e-4), 1.0, exact->x, exact->y);
    print_message("rk4 (switches at step boundaries) against adaptive at 1e-11: dt 1e-3 %.3e, "
                  "1e-4 %.3e (ratio %.2f)\n",
                  e3, e4, e3 / e4);
    assert_true(e3 / e4 > 6.0 && e3 / e4 < 14.0);
    /* within the tolerance, and never worse for a tighter one (the steps
     * are cut short by the switches, so the error can stay where it is) */
    double prev = INFINITY;
    for (int k = 0; k < 3; k++) {
        double tol = pow(10.0, -5.0 - 2.0 * k);
        anet_sim *a = adaptive_sheet("adaptive", 0.05, tol);
        anet_sim_advance(a, 20);
        anet_stepper_counters ac;
        anet_stepper_get_counters(a->stepper, &ac);
        long evals = anet_stepper_force_evals(a->stepper), steps = ac.ode_steps;
        double e = rms_from(a, 0.0, exact->x, exact->y);
        print_message("adaptive at tolerance %.0e: error %.3e, %ld steps, %ld force evaluations\n",
                      tol, e, steps, evals);
        assert_true(e < tol);
        assert_true(e <= 1.1 * prev);
        prev = e;
    }
    free_sim(exact);

    /* frozen states (no switches to cut the steps short): the error follows
     * the tolerance, against rk4 at dt = 1e-4 */
    /* for three seeds of the frozen states: the error follows the
     * tolerance. GSL's control keeps each step's estimated local error
     * under tol with a safety margin; the RMS error after the interval
     * came out 1.2 % to 5.5 % of tol at every seed and tolerance here, so
     * it must lie within [tol / 300, tol / 5] (a factor 3.6 each way: a
     * tolerance read 10 times looser or tighter fails) and fall at least
     * 10 times for 100 times tighter */
    for (int seed = 1; seed <= 3; seed++) {
        char ss[64];
        snprintf(ss, sizeof ss, "activity.seed=%d", seed);
        anet_sim *ref = sheet_with2("rk4", 1e-4, 0.6, "activity.switching=\"frozen\"", ss, NULL);
        anet_sim_advance(ref, 10000);
        prev = INFINITY;
        for (int k = 0; k < 3; k++) {
            double tol = pow(10.0, -4.0 - 2.0 * k);
            char ts[64];
            snprintf(ts, sizeof ts, "dynamics.tolerance=%g", tol);
            anet_sim *a =
                sheet_with2("adaptive", 1.0, 0.6, "activity.switching=\"frozen\"", ts, ss);
            anet_sim_advance(a, 1); /* one interval of 1: its own steps inside */
            anet_stepper_counters ac;
            anet_stepper_get_counters(a->stepper, &ac);
            long evals = anet_stepper_force_evals(a->stepper), steps = ac.ode_steps;
            double e = rms_from(a, 0.0, ref->x, ref->y);
            print_message("adaptive, frozen states (seed %d), tolerance %.0e: error %.3e (%.3f of "
                          "it), %ld steps, %ld force evaluations\n",
                          seed, tol, e, e / tol, steps, evals);
            assert_true(e < tol / 5.0);
            assert_true(e > tol / 300.0);
            assert_true(e < 0.1 * prev);
            prev = e;
        }
        free_sim(ref);
    }
}

/* ---- the stepper interface ---- */

/* Every type makes its own state and frees it; its counters start at 0 and
 * count what its step did (rkc its stages, backward-euler its Newton and
 * CG iterations, adaptive its steps); a step returns ANET_OK with finite
 * positions; anet_stepper_eval is anet_forces_apply counted once. */
static void stepper_types_own_their_state(void **state)
{
    (void)state;
    anet_stepper_free(NULL);
    anet_sim *sim = sheet("heun", 0.01, 0.6);
    const anet_lattice *lat = sim->lat;
    const double cut = sim->scene->activity.cutoff;
    size_t n = (size_t)lat->n_nodes;
    double *x = malloc(n * sizeof *x), *y = malloc(n * sizeof *y);
    double *fx = malloc(n * sizeof *fx), *fy = malloc(n * sizeof *fy);
    double *gx = malloc(n * sizeof *gx), *gy = malloc(n * sizeof *gy);
    assert_true(x && y && fx && fy && gx && gy);
    for (const anet_stepper_type *const *tp = anet_stepper_types(); *tp != NULL; tp++) {
        const anet_stepper_type *t = *tp;
        anet_stepper *st = anet_stepper_alloc(t, lat, cut, NULL);
        assert_non_null(st);
        assert_ptr_equal(anet_stepper_type_of(st), t);
        assert_int_equal(anet_stepper_force_evals(st), 0);
        anet_stepper_counters c;
        memset(&c, 0xff, sizeof c);
        anet_stepper_get_counters(st, &c);
        assert_true(c.rkc_stages == 0 && c.rkc_rho == 0.0 && c.newton_iters == 0 &&
                    c.cg_iters == 0 && c.ode_steps == 0 && c.ode_failures == 0);

        memcpy(x, sim->x, n * sizeof *x);
        memcpy(y, sim->y, n * sizeof *y);
        assert_int_equal(anet_stepper_apply(st, sim->fa, 0.01, x, y), ANET_OK);
        for (size_t i = 0; i < n; i++)
            assert_true(isfinite(x[i]) && isfinite(y[i]));
        long ev = anet_stepper_force_evals(st);
        anet_stepper_get_counters(st, &c);
        print_message("%-14s one step: %ld force evaluations; rkc %d stages (rho %.3g), "
                      "newton %d, cg %d, ode steps %ld\n",
                      t->name, ev, c.rkc_stages, c.rkc_rho, c.newton_iters, c.cg_iters,
                      c.ode_steps);
        if (t->force_evals > 0)
            assert_int_equal(ev, t->force_evals);
        if (strcmp(t->name, "rkc") == 0) {
            assert_true(c.rkc_stages >= 2 && c.rkc_rho > 0.0);
            assert_int_equal(ev, c.rkc_stages);
        } else
            assert_true(c.rkc_stages == 0 && c.rkc_rho == 0.0);
        if (strcmp(t->name, "backward-euler") == 0) {
            /* a force evaluation per Newton iteration and at the converged
             * point, a Hessian product per CG iteration */
            assert_true(c.newton_iters >= 1 && c.cg_iters >= 1);
            assert_int_equal(ev, c.newton_iters + 1 + c.cg_iters);
        } else
            assert_true(c.newton_iters == 0 && c.cg_iters == 0);
        if (strcmp(t->name, "adaptive") == 0)
            assert_true(c.ode_steps >= 1 && c.ode_failures == 0 && ev >= 6 * c.ode_steps);
        else
            assert_true(c.ode_steps == 0 && c.ode_failures == 0);

        anet_stepper_eval(st, sim->fa, x, y, fx, fy);
        assert_int_equal(anet_stepper_force_evals(st), ev + 1);
        anet_forces_apply(anet_stepper_forces(st), x, y, sim->fa, gx, gy);
        assert_int_equal(anet_stepper_force_evals(st), ev + 1); /* the raw kernel: not counted */
        assert_memory_equal(fx, gx, n * sizeof *fx);
        assert_memory_equal(fy, gy, n * sizeof *fy);
        anet_stepper_free(st);
    }

    /* the adaptive method's tolerance is its desc's: looser, fewer evaluations */
    const anet_stepper_type *ad = anet_stepper_lookup("adaptive");
    long evals[2];
    const double tols[2] = {1e-3, 1e-9};
    for (int k = 0; k < 2; k++) {
        anet_stepper_desc d = {.tolerance = tols[k]};
        anet_stepper *st = anet_stepper_alloc(ad, lat, cut, &d);
        assert_non_null(st);
        memcpy(x, sim->x, n * sizeof *x);
        memcpy(y, sim->y, n * sizeof *y);
        assert_int_equal(anet_stepper_apply(st, sim->fa, 0.5, x, y), ANET_OK);
        evals[k] = anet_stepper_force_evals(st);
        anet_stepper_free(st);
    }
    assert_true(evals[0] < evals[1]);
    free(x);
    free(y);
    free(fx);
    free(fy);
    free(gx);
    free(gy);
    free_sim(sim);
}

/* A step the method cannot finish is a status, not only NaN: the adaptive
 * method over its evaluation budget gives its interval up with
 * ANET_ENUMERIC and non-finite positions; anet_sim_advance stops at that
 * step, and anet_sim_run stops there at once with the message of a
 * non-finite state (not at the next check). */
static void a_failed_step_stops_the_run(void **state)
{
    (void)state;
    anet_sim *a = sheet("adaptive", 0.05, 0.6);
    anet_stepper_set_eval_budget(a->stepper, 1);
    assert_int_equal(anet_sim_advance(a, 5), ANET_ENUMERIC);
    assert_int_equal(a->step, 1);
    assert_false(isfinite(a->x[0]));
    anet_stepper_counters c;
    anet_stepper_get_counters(a->stepper, &c);
    assert_int_equal(c.ode_failures, 1);
    free_sim(a);

    /* no budget: the same sheet runs on */
    a = sheet("adaptive", 0.05, 0.6);
    assert_int_equal(anet_sim_advance(a, 5), ANET_OK);
    assert_int_equal(a->step, 5);
    free_sim(a);

    a = sheet("adaptive", 0.05, 0.6);
    anet_stepper_set_eval_budget(a->stepper, 1);
    anet_error err;
    anet_error_reset(&err);
    assert_int_equal(anet_sim_run(a, NULL, 0, NULL, &err), ANET_ENUMERIC);
    assert_int_equal(err.status, ANET_ENUMERIC);
    print_message("%s\n", err.text);
    assert_non_null(strstr(err.text, "numerical failure at t = 0.05 (step 1): node 0 has a "
                                     "non-finite position"));
    assert_int_equal(a->step, 1);
    free_sim(a);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(forces_are_minus_the_gradient),
        cmocka_unit_test(fused_evaluation_matches),
        cmocka_unit_test(dimer_relaxation),
        cmocka_unit_test(convergence_orders),
        cmocka_unit_test(auto_meets_its_tolerance),
        cmocka_unit_test(rkc_stages_and_interval),
        cmocka_unit_test(rkc_stable_beyond_heun),
        cmocka_unit_test(events_convergence),
        cmocka_unit_test(uniform_steady_state_is_linear_response),
        cmocka_unit_test(dimer_mean_field_agrees_where_linear),
        cmocka_unit_test(relax_finds_the_steady_state),
        cmocka_unit_test(explicit_methods_fail_just_beyond_their_limit),
        cmocka_unit_test(explicit_methods_are_the_tables),
        cmocka_unit_test(backward_euler_stable_at_any_dt),
        cmocka_unit_test(adaptive_steps_onto_switches),
        cmocka_unit_test(uniform_contraction),
        cmocka_unit_test(centre_of_mass_does_not_drift),
        cmocka_unit_test(zero_length_active_bond),
        cmocka_unit_test(stepper_types_own_their_state),
        cmocka_unit_test(a_failed_step_stops_the_run),
    };
    return cmocka_run_group_tests(tests, NULL, NULL);
}
