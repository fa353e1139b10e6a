/* Measured against predicted stability limits (limits.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_rng.h>

#include "core/rng.h"
#include "io/csv.h"
#include "sim/hessian.h"
#include "sim/sim.h"
#include "sim/stability.h"
#include "sim/stepper.h"
#include "study/charts.h"
#include "study/limits.h"

#define MAX_METHODS   8
#define BISECT_ITERS  30
#define BRACKET_TRIES 12
/* The nudge (b) of every node before a probe: without it a sheet at rest
 * (f = 0, no jitter) has no stiff-mode content to grow, and every dt
 * "passes". Small enough that lambda_max moves by far less than the 5 % the
 * criterion resolves. */
#define NUDGE 1e-6
/* The half-step test looks no further while the runs at dt and dt/2 end
 * within this RMS distance (b) of each other. So small a difference is
 * below the error the study's own heun makes at dt = 0.01 by taking the
 * switches on its step grid (about 5e-4 b at T = 1, docs/methods.md), so it
 * cannot be called wrong; one collapsed bond chattering with an amplitude
 * of 0.035 b reaches it on the 50 x 50 sheet (0.009 b on 12 x 12). Without
 * it, trajectories that pass a bond near zero length (far from the
 * asymptotic regime of the error) fail steps well inside the limit. */
#define HALF_FLOOR 1e-3
/* The finest run of the half-step test: dt / 2^HALF_LEVELS. */
#define HALF_LEVELS 4

const char *anet_limits_verdict_name(int verdict)
{
    static const char *const names[] = {"none", "nonfinite", "energy", "half-step"};
    return verdict >= 0 && verdict <= ANET_LIMITS_HALF ? names[verdict] : "?";
}

/* One probe's state and scratch: the case's sheet, its nudged start, the
 * end positions of two runs (a, b). */
typedef struct {
    const anet_sim *sim;
    int n, steps;
    double *x0, *y0, *xa, *ya, *xb, *yb;
} probe;

/* Swaps two position buffers. */
static void swap_buffers(double **a, double **b)
{
    double *t = *a;
    *a = *b;
    *b = t;
}

/* Does method fail at dt from the probe's start? Fills o. The half-step
 * test, after the same time N dt: d_k = |x(dt/2^(k-1)) - x(dt/2^k)| (RMS)
 * for k = 1, 2, ... until some d_m <= HALF_FLOOR (at most HALF_LEVELS); dt
 * passes if that happens and d_k <= 2^(p+2) d_(k+1) for every k < m, p the
 * method's order. A convergent method's d shrinks 2^p times per halving of
 * dt (the factor 4 is room for the pre-asymptotic regime and the soft
 * law's jump in curvature); a spurious oscillation that the run at
 * dt/2^(k-1) has and the finer runs do not breaks that, at any level, and
 * so does a run that raises E: a run that is not converged itself certifies
 * no coarser one. Usually d_1 is below the floor and one run at dt/2 is all
 * it costs. */
static int criterion(probe *p, const char *method, double dt, anet_limits_outcome *o,
                     anet_error *err)
{
    anet_stability_probe a;
    o->verdict = ANET_LIMITS_PASS;
    o->step = 0;
    o->half = o->quarter = NAN;
    double *cx = p->xa, *cy = p->ya, *nx = p->xb, *ny = p->yb;
    int rc = anet_stability_trace(p->sim, p->x0, p->y0, method, dt, p->steps, 1, &a, cx, cy, err);
    if (rc != ANET_OK)
        return rc;
    if (!a.finite || a.rose) {
        o->verdict = a.finite ? ANET_LIMITS_ENERGY : ANET_LIMITS_NONFINITE;
        o->step = a.first_step;
        return ANET_OK;
    }
    const int order = anet_stepper_lookup(method)->order;
    double d_prev = NAN;
    int pass = 0;
    for (int k = 1; k <= HALF_LEVELS; k++) {
        rc = anet_stability_trace(p->sim, p->x0, p->y0, method, ldexp(dt, -k), p->steps << k, 1, &a,
                                  nx, ny, err);
        if (rc != ANET_OK)
            return rc;
        if (!a.finite || a.rose)
            break;
        double d = anet_study_rms(cx, cy, nx, ny, p->n);
        if (k == 1)
            o->half = d;
        else if (k == 2)
            o->quarter = d;
        if (!isfinite(d) || (k > 1 && !(d_prev <= ldexp(d, order + 2))))
            break;
        if (d <= HALF_FLOOR) {
            pass = 1;
            break;
        }
        d_prev = d;
        swap_buffers(&cx, &nx);
        swap_buffers(&cy, &ny);
    }
    if (!pass) {
        o->verdict = ANET_LIMITS_HALF;
        o->step = p->steps;
    }
    return ANET_OK;
}

#define PROBE_SAMPLES 10

/* The largest lambda_max (Lanczos to 1e-8) at the start and at
 * PROBE_SAMPLES points along the run at dt/2 for 2N steps: the trajectory
 * a probe at dt follows, as the exact flow does, while it is stable. */
static int lambda_along(probe *p, const char *method, double dt, double lam0, double *lam_max,
                        anet_error *err)
{
    const anet_sim *sim = p->sim;
    const double *fa = sim->n_links > 0 ? sim->fa : NULL;
    const double ls = sim->scene->activity.cutoff;
    double *cx = p->xa, *cy = p->ya, *nx = p->xb, *ny = p->yb;
    memcpy(cx, p->x0, (size_t)p->n * sizeof *cx);
    memcpy(cy, p->y0, (size_t)p->n * sizeof *cy);
    *lam_max = lam0;
    int done = 0, total = 2 * p->steps;
    for (int k = 1; k <= PROBE_SAMPLES && done < total; k++) {
        int chunk = (int)((long)total * k / PROBE_SAMPLES) - done;
        if (chunk < 1)
            continue;
        anet_stability_probe pr;
        int rc = anet_stability_trace(sim, cx, cy, method, 0.5 * dt, chunk, 0, &pr, nx, ny, err);
        if (rc != ANET_OK)
            return rc;
        done += chunk;
        if (!pr.finite) {
            *lam_max = NAN;
            return ANET_OK;
        }
        double lam = 0.0;
        if (anet_hessian_lambda_max(sim->lat, nx, ny, fa, ls, 3000, 1e-8, &lam) != ANET_OK)
            return anet_error_set(err, ANET_ENOMEM, "out of memory for Lanczos");
        *lam_max = fmax(*lam_max, lam);
        swap_buffers(&cx, &nx);
        swap_buffers(&cy, &ny);
    }
    return ANET_OK;
}

int anet_limits_bisect(anet_limits_test test, void *ctx, double guess, double *limit,
                       anet_error *err)
{
    double lo = 0.5 * guess, hi = 2.0 * guess;
    int rc, k, pass = 0;
    *limit = NAN;
    for (k = 0; k < BRACKET_TRIES; k++) {
        if ((rc = test(ctx, lo, &pass, err)) != ANET_OK)
            return rc;
        if (pass)
            break;
        hi = lo;
        lo *= 0.5;
    }
    if (k == BRACKET_TRIES)
        return ANET_OK;
    for (k = 0; k < BRACKET_TRIES; k++) {
        if ((rc = test(ctx, hi, &pass, err)) != ANET_OK)
            return rc;
        if (!pass)
            break;
        lo = hi;
        hi *= 2.0;
    }
    if (k == BRACKET_TRIES)
        return ANET_OK;
    for (int i = 0; i < BISECT_ITERS; i++) {
        double mid = sqrt(lo * hi);
        if ((rc = test(ctx, mid, &pass, err)) != ANET_OK)
            return rc;
        if (pass)
            lo = mid;
        else
            hi = mid;
    }
    *limit = lo;
    return ANET_OK;
}

/* The criterion of one method as a test for the bisection. */
typedef struct {
    probe *p;
    const char *method;
} method_test;

static int passes(void *ctx, double dt, int *pass, anet_error *err)
{
    const method_test *t = ctx;
    anet_limits_outcome o;
    int rc = criterion(t->p, t->method, dt, &o, err);
    *pass = o.verdict == ANET_LIMITS_PASS;
    return rc;
}

/* Everything measured of one method at one case (row: its case set). */
static int run_method(probe *p, const char *method, anet_limits_row *r, anet_error *err)
{
    r->method = method;
    r->c = anet_stepper_lookup(method)->stability;
    r->predicted = r->c / r->lambda;
    r->lambda_probe = NAN;
    method_test t = {p, method};
    int rc;
    if ((rc = criterion(p, method, 0.95 * r->predicted, &r->at095, err)) != ANET_OK ||
        (rc = criterion(p, method, 1.05 * r->predicted, &r->at105, err)) != ANET_OK ||
        (rc = anet_limits_bisect(passes, &t, r->predicted, &r->measured, err)) != ANET_OK)
        return rc;
    if (isfinite(r->measured))
        rc = lambda_along(p, method, r->measured, r->lambda, &r->lambda_probe, err);
    return rc;
}

/* Tics at 1, 2 and 5 times the powers of ten in [lo, hi], as a gnuplot
 * list, into buf. */
static void log_tics(double lo, double hi, char *buf, size_t n)
{
    size_t k = 0;
    buf[k++] = '(';
    buf[k] = '\0';
    int first = 1;
    for (int e = (int)floor(log10(lo)); e <= (int)ceil(log10(hi)) && k + 32 < n; e++)
        for (int m = 0; m < 3; m++) {
            double v = (m == 0 ? 1.0 : m == 1 ? 2.0 : 5.0) * pow(10.0, e);
            if (v < lo || v > hi)
                continue;
            k += (size_t)snprintf(buf + k, n - k, "%s%g", first ? "" : ", ", v);
            first = 0;
        }
    snprintf(buf + k, n - k, ")");
}

/* What the charts of limits.csv need to know. */
typedef struct {
    const char *title;
    const char *const *methods; /* the methods with a limit */
    int n_methods;
    const double *forces, *times;
    int n_forces, n_times;
    double lo, hi; /* the range of the limits (both axes of chart 0) */
} limits_charts;

/* Chart 0, limits: measured against predicted; chart 1, limits_force: the
 * limits against f, a panel per method (anet_study_charts sets the terminal,
 * the output and the separator ','). The CSV's columns: 1 force, 2 time,
 * 5 method, 7 predicted, 8 measured, 18 predicted_probe. */
static void limits_chart(FILE *f, int chart, const void *ctx)
{
    const limits_charts *lc = ctx;
    /* the shared plumbing's canvas is one size for every chart; these want
     * room for their legends (a 2 x 2 panel layout for the second) */
    const int w = chart == 0 ? 1150 : 1300, h = chart == 0 ? 780 : 1000;
    fprintf(f,
            "set encoding utf8\nif (GPVAL_TERM eq 'svg') { set terminal svg size %d,%d font "
            "'DejaVu Sans,11' dynamic } else { set terminal pngcairo size %d,%d font 'DejaVu "
            "Sans,11' }\n",
            w, h, w, h);
    /* one table per method and state time (force, predicted, measured,
     * predicted along the probe), so that a line joins its own points only */
    for (int m = 0; m < lc->n_methods; m++)
        for (int t = 0; t < lc->n_times; t++)
            fprintf(f,
                    "set table $m%dt%d\nplot 'limits.csv' every ::1 using 1:7:8:18 with "
                    "table if (strcol(5) eq '%s' && abs($2 - %.17g) < 1e-9)\nunset table\n",
                    m, t, lc->methods[m], lc->times[t]);
    fprintf(f, "set datafile separator whitespace\n");
    /* filled shapes (the open shape is one less) and colours, by method */
    static const int pt[8] = {7, 5, 9, 13, 11, 3, 1, 15};
    static const char *const color[8] = {"#0072b2", "#d55e00", "#009e73", "#cc79a7",
                                         "#e69f00", "#56b4e9", "#f0e442", "#000000"};
    const char *tcolor[4] = {"#0072b2", "#d55e00", "#009e73", "#7f3fbf"};
    char tics[600];
    if (chart == 0) {
        log_tics(lc->lo, lc->hi, tics, sizeof tics);
        fprintf(f,
                "set logscale xy\nset key outside right top box opaque spacing 1.2\n"
                "set size ratio -1\nset xrange [%.6g:%.6g]\nset yrange [%.6g:%.6g]\n"
                "set xtics %s\nset ytics %s\nset samples 200\n"
                "set title \"%s:\\nmeasured against predicted stability limit\"\n"
                "set xlabel 'predicted limit c / λ_{max} (γ/K)'\n"
                "set ylabel 'measured limit: the largest dt that does not fail (γ/K)'\n"
                "plot '+' using 1:(0.95*$1):(1.05*$1) with filledcurves fc rgb '#d9d9d9' "
                "fs solid 1.0 noborder title 'within 0.95 .. 1.05 of predicted', \\\n"
                "     x with lines lw 1.5 lc rgb 'black' title 'measured = predicted'",
                lc->lo, lc->hi, lc->lo, lc->hi, tics, tics, lc->title);
        for (int pass = 0; pass < 2; pass++)
            for (int m = 0; m < lc->n_methods; m++)
                for (int s = 0; s < lc->n_times; s++) {
                    fprintf(f, ", \\\n     $m%dt%d using %d:3 with points pt %d ps %s lc rgb '%s' ",
                            m, s, pass == 0 ? 2 : 4, pt[m % 8] - pass, pass == 0 ? "1.6" : "1.3",
                            color[m % 8]);
                    if (s > 0)
                        fprintf(f, "notitle");
                    else if (pass == 0)
                        fprintf(f, "title '%s: c / λ_{max} at the state'", lc->methods[m]);
                    else
                        fprintf(f, "title '%s: c / (largest λ_{max} along the probe)'",
                                lc->methods[m]);
                }
        fprintf(f, "\n");
        return;
    }
    /* room above the data for the legends */
    log_tics(lc->lo, 4.0 * lc->hi, tics, sizeof tics);
    const double f0 = lc->forces[0], f1 = lc->forces[lc->n_forces - 1];
    const double span = fmax(f1 - f0, 1.0);
    fprintf(f,
            "set multiplot layout %d,2 title \"%s: stability limit against force\\n"
            "solid lines: predicted c / λ_{max} at the state; dashed: c / (largest "
            "λ_{max} along the probe); points: measured\"\n"
            "set logscale y\nset key inside top right box opaque font ',9'\n"
            "set xrange [%.6g:%.6g]\nset xlabel 'active force f (K b)'\n"
            "set ylabel 'dt limit (γ/K)'\nset yrange [%.6g:%.6g]\nset ytics %s\n",
            (lc->n_methods + 1) / 2, lc->title, f0 - 0.05 * span, f1 + 0.05 * span, lc->lo,
            4.0 * lc->hi, tics);
    for (int m = 0; m < lc->n_methods; m++) {
        fprintf(f, "set title '%s'\nplot ", lc->methods[m]);
        for (int s = 0; s < lc->n_times; s++)
            fprintf(f,
                    "%s$m%dt%d using 1:2 with lines lw 2 lc rgb '%s' title 'T = %g: "
                    "predicted', \\\n     $m%dt%d using 1:4 with lines lw 1.2 dt 2 lc rgb "
                    "'%s' title 'T = %g: along the probe', \\\n     $m%dt%d using 1:3 with "
                    "points pt %d ps 1.5 lc rgb '%s' title 'T = %g: measured'",
                    s > 0 ? ", \\\n     " : "", m, s, tcolor[s % 4], lc->times[s], m, s,
                    tcolor[s % 4], lc->times[s], m, s, 5 + 2 * (s % 4), tcolor[s % 4],
                    lc->times[s]);
        fprintf(f, "\n");
    }
    fprintf(f, "unset multiplot\n");
}

/* The probe's arrays for n nodes (probe_free undoes a partial one). */
static int probe_alloc(probe *p, int n, anet_error *err)
{
    size_t sz = (size_t)n * sizeof(double);
    p->n = n;
    p->x0 = malloc(sz);
    p->y0 = malloc(sz);
    p->xa = malloc(sz);
    p->ya = malloc(sz);
    p->xb = malloc(sz);
    p->yb = malloc(sz);
    if (!p->x0 || !p->y0 || !p->xa || !p->ya || !p->xb || !p->yb)
        return anet_error_set(err, ANET_ENOMEM, "out of memory");
    return ANET_OK;
}

static void probe_free(probe *p)
{
    free(p->x0);
    free(p->y0);
    free(p->xa);
    free(p->ya);
    free(p->xb);
    free(p->yb);
}

const char *anet_limits_verdict_text(const anet_limits_outcome *o, char *buf, size_t n)
{
    if (o->verdict == ANET_LIMITS_PASS)
        snprintf(buf, n, "stable");
    else
        snprintf(buf, n, "%s@%d", anet_limits_verdict_name(o->verdict), o->step);
    return buf;
}

/* "%.*g" of x, or "" when it is not finite (gnuplot skips empty fields). */
static const char *num(char *buf, size_t n, int digits, double x)
{
    if (isfinite(x))
        snprintf(buf, n, "%.*g", digits, x);
    else
        buf[0] = '\0';
    return buf;
}

/* One row of limits.csv. */
static int write_row(anet_csv *csv, const anet_limits_row *r, anet_error *err)
{
    const double ratio = r->measured / r->predicted;
    const double pred_probe = r->c / r->lambda_probe;
    char v[10][32], b95[40];
    return anet_csv_row(
        csv, err, "%.10g,%.10g,%d,%.10g,%s,%.10g,%.10g,%s,%s,%s,%s,%d,%s,%s,%s,%s,%s,%s,%s",
        r->force, r->time, r->n_on, r->lambda, r->method, r->c, r->predicted,
        num(v[0], 32, 10, r->measured), num(v[1], 32, 6, ratio),
        anet_limits_verdict_text(&r->at095, b95, sizeof b95),
        anet_limits_verdict_name(r->at105.verdict), r->at105.step, num(v[2], 32, 4, r->at095.half),
        num(v[3], 32, 4, r->at095.quarter), num(v[4], 32, 4, r->at105.half),
        num(v[5], 32, 4, r->at105.quarter), num(v[6], 32, 10, r->lambda_probe),
        num(v[7], 32, 10, pred_probe), num(v[8], 32, 6, r->measured / pred_probe));
}

/* The sheet for force f: the scene with telegraph switching and one
 * protocol stage at f lasting t_end, its own method and dt. */
static anet_sim *sheet_at(const anet_scene *scene, double f, double t_end, anet_scene **copy,
                          anet_error *err)
{
    const anet_scene_dynamics *d = &scene->dynamics;
    anet_study_run r = {d->method, d->dt, d->tolerance, ANET_SWITCH_TELEGRAPH, -1, f, t_end,
                        -1.0,      0};
    if ((*copy = anet_study_scene(scene, &r, err)) == NULL)
        return NULL;
    (*copy)->dynamics.allow_unstable = d->allow_unstable;
    anet_sim *sim = anet_sim_alloc(*copy, err);
    if (sim == NULL) {
        anet_scene_free(*copy);
        *copy = NULL;
    }
    return sim;
}

/* The case at the sheet's current state: the nudged start (the same at
 * every case), its ON links and lambda_max. */
static int case_start(probe *p, const anet_sim *sim, anet_limits_row *row, anet_error *err)
{
    gsl_rng *rng = anet_rng_alloc(0x6c696d697473ULL, 1);
    if (rng == NULL)
        return anet_error_set(err, ANET_ENOMEM, "out of memory");
    for (int i = 0; i < p->n; i++) {
        p->x0[i] = sim->x[i] + NUDGE * (2.0 * gsl_rng_uniform(rng) - 1.0);
        p->y0[i] = sim->y[i] + NUDGE * (2.0 * gsl_rng_uniform(rng) - 1.0);
    }
    gsl_rng_free(rng);
    p->sim = sim;
    row->n_on = 0;
    for (int l = 0; l < sim->n_links; l++)
        row->n_on += sim->fa[sim->link_slot[l]] != 0.0;
    const double *fa = sim->n_links > 0 ? sim->fa : NULL;
    if (anet_hessian_lambda_max(sim->lat, p->x0, p->y0, fa, sim->scene->activity.cutoff, 3000,
                                1e-10, &row->lambda) != ANET_OK)
        return anet_error_set(err, ANET_ENOMEM, "out of memory for Lanczos");
    return ANET_OK;
}

/* The stepper table's methods with a stability limit, into names. */
static int limited_methods(const char **names)
{
    const anet_stepper_type *const *t = anet_stepper_types();
    int n = 0;
    for (int i = 0; t[i] != NULL && n < MAX_METHODS; i++)
        if (t[i]->stability > 0.0)
            names[n++] = t[i]->name;
    return n;
}

/* Every state time of the sheet sim at force f (it runs there): its cases'
 * rows into csv, the range of the limits into lo, hi. */
static int force_cases(const anet_limits_desc *d, anet_sim *sim, double f, probe *p,
                       const char *const *methods, int n_methods, anet_csv *csv,
                       const anet_limits_observer *obs, double *lo, double *hi, anet_error *err)
{
    int rc = ANET_OK;
    for (int ti = 0; ti < d->n_times && rc == ANET_OK; ti++) {
        if (anet_sim_advance(sim, anet_sim_time_to_step(sim, d->times[ti])) == ANET_ENOMEM) {
            rc = anet_error_set(err, ANET_ENOMEM, "out of memory");
            break;
        }
        if (anet_sim_check_finite(sim, err) != ANET_OK) {
            anet_error_reset(err);
            rc = anet_error_set(err, ANET_ENUMERIC,
                                "the scene's own run (%s at dt = %g, f = %g) blew up before "
                                "T = %g (positions non-finite or beyond any physical "
                                "distance): its dt is beyond its own stability limit there; "
                                "use a smaller dynamics.dt or a larger activity.cutoff "
                                "(the rows so far are in %s/limits.csv)",
                                anet_stepper_type_of(sim->stepper)->name, sim->dt, f, d->times[ti],
                                d->outdir);
            break;
        }
        anet_limits_row row = {.force = f, .time = d->times[ti]};
        if ((rc = case_start(p, sim, &row, err)) != ANET_OK)
            break;
        for (int m = 0; m < n_methods && rc == ANET_OK; m++) {
            if ((rc = run_method(p, methods[m], &row, err)) != ANET_OK)
                break;
            *lo = fmin(*lo, row.predicted);
            *hi = fmax(*hi, row.predicted);
            if (isfinite(row.measured)) {
                *lo = fmin(*lo, row.measured);
                *hi = fmax(*hi, row.measured);
            }
            if ((rc = write_row(csv, &row, err)) == ANET_OK && obs->row != NULL)
                rc = obs->row(obs->ctx, &row, err);
        }
    }
    return rc;
}

int anet_limits_run(const anet_scene *scene, const anet_limits_desc *d,
                    const anet_limits_observer *obs, anet_error *err)
{
    const char *methods[MAX_METHODS];
    const int n_methods = limited_methods(methods);
    probe p;
    memset(&p, 0, sizeof p);
    p.steps = d->steps;
    anet_csv *csv = NULL;
    double lo = INFINITY, hi = 0.0;
    char title[200], path[1200];
    int rc = anet_mkdirs(d->outdir, err);
    if (rc != ANET_OK)
        return rc;
    const double t_end = d->times[d->n_times - 1];
    for (int fi = 0; fi < d->n_forces && rc == ANET_OK; fi++) {
        anet_scene *copy = NULL;
        /* a protocol needs a time > 0; the sheet is never run past t_end */
        anet_sim *sim = sheet_at(scene, d->forces[fi], t_end > 0.0 ? t_end : 1.0, &copy, err);
        if (sim == NULL) {
            rc = err->status;
            break;
        }
        if (fi == 0) { /* the first sheet names the study */
            snprintf(title, sizeof title, "%d x %d sheet, %s at dt = %g to T, N = %d steps",
                     sim->lat->rows, sim->lat->cols, anet_stepper_type_of(sim->stepper)->name,
                     sim->dt, d->steps);
            snprintf(path, sizeof path, "%s/limits.csv", d->outdir);
            if ((rc = probe_alloc(&p, sim->lat->n_nodes, err)) == ANET_OK &&
                (csv = anet_csv_open(path,
                                     "force,time,n_on,lambda_max,method,c,predicted,measured,"
                                     "ratio,at_095,at_105,step_105,half_095,quarter_095,"
                                     "half_105,quarter_105,lambda_probe,predicted_probe,"
                                     "ratio_probe",
                                     err)) == NULL)
                rc = err->status;
            if (rc == ANET_OK && obs->begin != NULL)
                rc = obs->begin(obs->ctx, title, err);
        }
        if (rc == ANET_OK)
            rc =
                force_cases(d, sim, d->forces[fi], &p, methods, n_methods, csv, obs, &lo, &hi, err);
        anet_sim_free(sim);
        anet_scene_free(copy);
    }
    int rc2 = anet_csv_close(csv, err);
    csv = NULL;
    if (rc == ANET_OK)
        rc = rc2;
    if (rc != ANET_OK)
        goto done;
    const char *names[2] = {"limits", "limits_force"};
    const limits_charts lc = {title,       methods,    n_methods, d->forces, d->times,
                              d->n_forces, d->n_times, lo / 1.5,  hi * 1.5};
    rc = anet_study_charts(d->outdir, "limits", names, 2, limits_chart, &lc, err);
done:
    anet_csv_close(csv, NULL);
    probe_free(&p);
    return rc;
}
