/* anet limits [SCENE] [-o DIR] [--set KEY=VALUE]... [--forces F,...] [--times T,...]
 *             [--steps N]
 *
 * Where each explicit method fails, measured against where it should
 * (docs/methods.md, "Measured stability limits"). For each force f and
 * state time T the scene's sheet is run with its own method and dt and
 * telegraph switching at f to time T; that state, its ON links frozen, is
 * the case. Per case: lambda_max of the frozen-state Hessian (Lanczos), and
 * for euler, heun, heun-full and rk4 the predicted limit c / lambda_max
 * (c from the stepper table) and the measured one: a bisection in log dt of
 * "fails within N steps" (positions not finite, the frozen-state energy E
 * rising in a step, or the run at dt ending away from the run at dt/2 by
 * more than its order allows: criterion()), from the state nudged by a
 * fixed 1e-6 b perturbation so every mode is present, and the largest
 * lambda_max along the probe's trajectory. Writes limits.csv, the charts
 * limits.{png,svg} (measured against predicted) and limits_force.{png,svg}
 * (the limits against f, a panel per method, a curve per T) and limits.gp,
 * the gnuplot script that drew them.
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_rng.h>

#include "cli/accuracy.h"
#include "cli/cli.h"
#include "core/rng.h"
#include "io/csv.h"
#include "sim/hessian.h"
#include "sim/sim.h"
#include "sim/stability.h"
#include "sim/stepper.h"

#define MAX_VALUES    32
#define N_METHODS     4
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

static const char *const methods[N_METHODS] = {"euler", "heun", "heun-full", "rk4"};

enum { V_PASS, V_NONFINITE, V_ENERGY, V_HALF };
static const char *const verdict_names[] = {"none", "nonfinite", "energy", "half-step"};

typedef struct {
    int verdict;    /* V_* */
    int step;       /* the step it fired at (V_HALF: N), 0 for V_PASS */
    double half;    /* RMS distance of the runs at dt and dt/2 (b); NAN if not run */
    double quarter; /* the same of the runs at dt/2 and dt/4; NAN if not run */
} outcome;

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
static int criterion(probe *p, const char *method, double dt, outcome *o, anet_error *err)
{
    anet_stability_probe a;
    o->verdict = V_PASS;
    o->step = 0;
    o->half = o->quarter = NAN;
    double *cx = p->xa, *cy = p->ya, *nx = p->xb, *ny = p->yb;
    int rc = anet_stability_trace(p->sim, p->x0, p->y0, method, dt, p->steps, 1, &a, cx, cy, err);
    if (rc != ANET_OK)
        return rc;
    if (!a.finite || a.rose) {
        o->verdict = a.finite ? V_ENERGY : V_NONFINITE;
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
        double d = anet_acc_rms(cx, cy, nx, ny, p->n);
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
        o->verdict = V_HALF;
        o->step = p->steps;
    }
    return ANET_OK;
}

typedef struct {
    double c, predicted, measured; /* measured: NAN when no bracket was found */
    outcome at095, at105;
    double lambda_probe; /* largest lambda_max along the probe at the measured limit; NAN: none */
} method_result;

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

/* The measured limit: a bracket [lo, hi] (lo passes, hi fails) found from
 * [predicted/2, 2 predicted] by halving or doubling, then BISECT_ITERS
 * bisections in log dt; the largest passing dt. */
static int measure(probe *p, const char *method, double predicted, double *measured,
                   anet_error *err)
{
    outcome o;
    double lo = 0.5 * predicted, hi = 2.0 * predicted;
    int rc, k;
    for (k = 0; k < BRACKET_TRIES; k++) {
        if ((rc = criterion(p, method, lo, &o, err)) != ANET_OK)
            return rc;
        if (o.verdict == V_PASS)
            break;
        hi = lo;
        lo *= 0.5;
    }
    if (k == BRACKET_TRIES) {
        *measured = NAN;
        return ANET_OK;
    }
    for (k = 0; k < BRACKET_TRIES; k++) {
        if ((rc = criterion(p, method, hi, &o, err)) != ANET_OK)
            return rc;
        if (o.verdict != V_PASS)
            break;
        lo = hi;
        hi *= 2.0;
    }
    if (k == BRACKET_TRIES) {
        *measured = NAN;
        return ANET_OK;
    }
    for (int i = 0; i < BISECT_ITERS; i++) {
        double mid = sqrt(lo * hi);
        if ((rc = criterion(p, method, mid, &o, err)) != ANET_OK)
            return rc;
        if (o.verdict == V_PASS)
            lo = mid;
        else
            hi = mid;
    }
    *measured = lo;
    return ANET_OK;
}

/* Parses a comma-separated list of numbers into v (at most MAX_VALUES),
 * each >= min when min_ok, sorted ascending, no repeats. */
static int parse_list(const char *opt, const char *s, int min_ok, double min, double *v, int *n,
                      anet_error *err)
{
    *n = 0;
    const char *p = s;
    if (*p == '\0')
        return anet_error_set(err, ANET_EUSAGE, "%s needs a comma-separated list of numbers", opt);
    for (;;) {
        char *end = NULL;
        errno = 0;
        double x = strtod(p, &end);
        if (end == p || (*end != ',' && *end != '\0') || errno != 0 || !isfinite(x))
            return anet_error_set(err, ANET_EUSAGE,
                                  "%s '%s': not a comma-separated list of numbers (e.g. 0,1,2)",
                                  opt, s);
        if (min_ok && x < min)
            return anet_error_set(err, ANET_EUSAGE, "%s '%s': %g is below %g", opt, s, x, min);
        if (*n == MAX_VALUES)
            return anet_error_set(err, ANET_EUSAGE, "%s '%s': at most %d values", opt, s,
                                  MAX_VALUES);
        v[(*n)++] = x;
        if (*end == '\0')
            break;
        p = end + 1;
    }
    for (int i = 1; i < *n; i++)
        for (int j = i; j > 0 && v[j - 1] > v[j]; j--) {
            double t = v[j];
            v[j] = v[j - 1];
            v[j - 1] = t;
        }
    for (int i = 1; i < *n; i++)
        if (v[i] == v[i - 1])
            return anet_error_set(err, ANET_EUSAGE, "%s '%s': %g appears twice", opt, s, v[i]);
    return ANET_OK;
}

/* The sheet for force f: the scene with telegraph switching and one
 * protocol stage at f lasting t_end. */
static int build(const anet_cli_scene_opts *o, double f, double t_end, anet_scene **scene,
                 anet_sim **sim, anet_error *err)
{
    const char *sets[ANET_MAX_SETS + 2];
    char p[160];
    int n = 0;
    for (int i = 0; i < o->n_sets; i++)
        sets[n++] = o->sets[i];
    snprintf(p, sizeof p, "protocol=({ force = %.17g; time = %.17g; })", f, t_end);
    sets[n++] = "activity.switching=\"telegraph\"";
    sets[n++] = p;
    return anet_cli_build(o->scene_path, sets, n, scene, sim, err);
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
    const double *forces, *times;
    int n_forces, n_times;
    double lo, hi; /* the range of the limits (both axes of chart 0) */
} limits_charts;

/* Chart 0, limits: measured against predicted; chart 1, limits_force: the
 * limits against f, a panel per method (anet_acc_charts sets the terminal,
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
    for (int m = 0; m < N_METHODS; m++)
        for (int t = 0; t < lc->n_times; t++)
            fprintf(f,
                    "set table $m%dt%d\nplot 'limits.csv' every ::1 using 1:7:8:18 with "
                    "table if (strcol(5) eq '%s' && abs($2 - %.17g) < 1e-9)\nunset table\n",
                    m, t, methods[m], lc->times[t]);
    fprintf(f, "set datafile separator whitespace\n");
    const int pt[N_METHODS] = {7, 5, 9, 13}; /* filled; the open shape is one less */
    const char *color[N_METHODS] = {"#0072b2", "#d55e00", "#009e73", "#cc79a7"};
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
            for (int m = 0; m < N_METHODS; m++)
                for (int s = 0; s < lc->n_times; s++) {
                    fprintf(f, ", \\\n     $m%dt%d using %d:3 with points pt %d ps %s lc rgb '%s' ",
                            m, s, pass == 0 ? 2 : 4, pt[m] - pass, pass == 0 ? "1.6" : "1.3",
                            color[m]);
                    if (s > 0)
                        fprintf(f, "notitle");
                    else if (pass == 0)
                        fprintf(f, "title '%s: c / λ_{max} at the state'", methods[m]);
                    else
                        fprintf(f, "title '%s: c / (largest λ_{max} along the probe)'", methods[m]);
                }
        fprintf(f, "\n");
        return;
    }
    /* room above the data for the legends */
    log_tics(lc->lo, 4.0 * lc->hi, tics, sizeof tics);
    const double f0 = lc->forces[0], f1 = lc->forces[lc->n_forces - 1];
    const double span = fmax(f1 - f0, 1.0);
    fprintf(f,
            "set multiplot layout 2,2 title \"%s: stability limit against force\\n"
            "solid lines: predicted c / λ_{max} at the state; dashed: c / (largest "
            "λ_{max} along the probe); points: measured\"\n"
            "set logscale y\nset key inside top right box opaque font ',9'\n"
            "set xrange [%.6g:%.6g]\nset xlabel 'active force f (K b)'\n"
            "set ylabel 'dt limit (γ/K)'\nset yrange [%.6g:%.6g]\nset ytics %s\n",
            lc->title, f0 - 0.05 * span, f1 + 0.05 * span, lc->lo, 4.0 * lc->hi, tics);
    for (int m = 0; m < N_METHODS; m++) {
        fprintf(f, "set title '%s'\nplot ", methods[m]);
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

/* Frees the probe's arrays. */
static void probe_free(probe *p)
{
    free(p->x0);
    free(p->y0);
    free(p->xa);
    free(p->ya);
    free(p->xb);
    free(p->yb);
}

static const char *verdict_text(const outcome *o, char *buf, size_t n)
{
    if (o->verdict == V_PASS)
        snprintf(buf, n, "stable");
    else
        snprintf(buf, n, "%s@%d", verdict_names[o->verdict], o->step);
    return buf;
}

/* Everything measured of one method at one case (lambda_max lam). */
static int run_method(probe *p, const char *method, double lam, method_result *r, anet_error *err)
{
    r->c = anet_stepper_lookup(method)->stability;
    r->predicted = r->c / lam;
    r->lambda_probe = NAN;
    int rc;
    if ((rc = criterion(p, method, 0.95 * r->predicted, &r->at095, err)) != ANET_OK ||
        (rc = criterion(p, method, 1.05 * r->predicted, &r->at105, err)) != ANET_OK ||
        (rc = measure(p, method, r->predicted, &r->measured, err)) != ANET_OK)
        return rc;
    if (isfinite(r->measured))
        rc = lambda_along(p, method, r->measured, lam, &r->lambda_probe, err);
    return rc;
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

/* One row of limits.csv and of the table. */
static int report(anet_csv *csv, double f, double t, int n_on, double lam, const char *method,
                  const method_result *r, anet_error *err)
{
    const double ratio = r->measured / r->predicted;
    const double pred_probe = r->c / r->lambda_probe;
    char v[10][32], b95[40], b105[40];
    int rc = anet_csv_row(
        csv, err, "%.10g,%.10g,%d,%.10g,%s,%.10g,%.10g,%s,%s,%s,%s,%d,%s,%s,%s,%s,%s,%s,%s", f, t,
        n_on, lam, method, r->c, r->predicted, num(v[0], 32, 10, r->measured),
        num(v[1], 32, 6, ratio), verdict_text(&r->at095, b95, sizeof b95),
        verdict_names[r->at105.verdict], r->at105.step, num(v[2], 32, 4, r->at095.half),
        num(v[3], 32, 4, r->at095.quarter), num(v[4], 32, 4, r->at105.half),
        num(v[5], 32, 4, r->at105.quarter), num(v[6], 32, 10, r->lambda_probe),
        num(v[7], 32, 10, pred_probe), num(v[8], 32, 6, r->measured / pred_probe));
    if (rc != ANET_OK)
        return rc;
    printf("%5g %6g %5d %10.5g %-9s %10.5g %10.5g %6.3f %-14s %-14s %10.5g %6.3f\n", f, t, n_on,
           lam, method, r->predicted, r->measured, ratio, b95,
           verdict_text(&r->at105, b105, sizeof b105), r->lambda_probe, r->measured / pred_probe);
    fflush(stdout);
    return ANET_OK;
}

int anet_cmd_limits(int argc, char **argv)
{
    anet_error err;
    anet_error_reset(&err);
    double forces[MAX_VALUES] = {0.0, 0.5, 1.0, 2.0, 4.0, 6.0};
    double times[MAX_VALUES] = {0.0, 20.0, 200.0};
    int n_forces = 6, n_times = 3, steps = 300;
    char *rest[ANET_MAX_SETS * 2 + 8];
    int n_rest = 0;
    for (int i = 2; i < argc; i++) {
        const char *v;
        int no_value = 0;
        /* a missing value is "": each option's own message says what it needs */
        if ((v = anet_cli_option_value(argc, argv, &i, "--forces", &no_value)) != NULL ||
            no_value) {
            if (parse_list("--forces", no_value ? "" : v, 0, 0.0, forces, &n_forces, &err) !=
                ANET_OK)
                return anet_cli_fail(&err);
        } else if ((v = anet_cli_option_value(argc, argv, &i, "--times", &no_value)) != NULL ||
                   no_value) {
            if (parse_list("--times", no_value ? "" : v, 1, 0.0, times, &n_times, &err) != ANET_OK)
                return anet_cli_fail(&err);
        } else if ((v = anet_cli_option_value(argc, argv, &i, "--steps", &no_value)) != NULL ||
                   no_value) {
            if (no_value)
                v = "";
            char *end = NULL;
            errno = 0;
            long s = strtol(v, &end, 10);
            if (end == v || *end != '\0' || errno != 0 || s < 1 || s > 1000000) {
                anet_error_set(&err, ANET_EUSAGE,
                               "--steps '%s': must be a whole number of steps "
                               "from 1 to 1000000",
                               v);
                return anet_cli_fail(&err);
            }
            steps = (int)s;
        } else if (n_rest < (int)(sizeof rest / sizeof rest[0])) {
            rest[n_rest++] = argv[i];
        }
    }
    anet_cli_scene_opts o;
    if (anet_cli_parse_scene_opts(n_rest, rest, 1, &o, &err) != ANET_OK)
        return anet_cli_fail(&err);
    if (o.outdir[0] == '.' && o.outdir[1] == '\0')
        o.outdir = "limits";

    int rc = anet_mkdirs(o.outdir, &err);
    if (rc != ANET_OK)
        return anet_cli_fail(&err);
    char path[1200];
    snprintf(path, sizeof path, "%s/limits.csv", o.outdir);
    anet_csv *csv = NULL;
    probe p;
    memset(&p, 0, sizeof p);
    p.steps = steps;
    anet_scene *scene = NULL;
    anet_sim *sim = NULL;
    gsl_rng *rng = NULL;
    double lo_all = INFINITY, hi_all = 0.0;
    char title[200] = "";
    double t_end = times[n_times - 1];
    for (int fi = 0; fi < n_forces; fi++) {
        double f = forces[fi];
        /* a protocol needs a time > 0; the sheet is never run past t_end */
        if ((rc = build(&o, f, t_end > 0.0 ? t_end : 1.0, &scene, &sim, &err)) != ANET_OK)
            goto fail;
        if (p.x0 == NULL) {
            p.n = sim->lat->n_nodes;
            size_t sz = (size_t)p.n * sizeof(double);
            p.x0 = malloc(sz);
            p.y0 = malloc(sz);
            p.xa = malloc(sz);
            p.ya = malloc(sz);
            p.xb = malloc(sz);
            p.yb = malloc(sz);
            if (!p.x0 || !p.y0 || !p.xa || !p.ya || !p.xb || !p.yb) {
                rc = anet_error_set(&err, ANET_ENOMEM, "out of memory");
                goto fail;
            }
            snprintf(title, sizeof title, "%d x %d sheet, %s at dt = %g to T, N = %d steps",
                     sim->lat->rows, sim->lat->cols, anet_stepper_type_of(sim->stepper)->name,
                     sim->dt, steps);
            csv = anet_csv_open(path,
                                "force,time,n_on,lambda_max,method,c,predicted,measured,ratio,"
                                "at_095,at_105,step_105,half_095,quarter_095,half_105,quarter_105,"
                                "lambda_probe,predicted_probe,ratio_probe",
                                &err);
            if (csv == NULL) {
                rc = err.status;
                goto fail;
            }
            printf("%s; telegraph switching; lambda_max by Lanczos to 1e-10\n", title);
            printf("%5s %6s %5s %10s %-9s %10s %10s %6s %-14s %-14s %10s %6s\n", "f", "T", "n_on",
                   "lambda_max", "method", "predicted", "measured", "ratio", "at 0.95x", "at 1.05x",
                   "lam_probe", "ratio_p");
            fflush(stdout);
        }
        for (int ti = 0; ti < n_times; ti++) {
            anet_sim_advance(sim, anet_sim_time_to_step(sim, times[ti]));
            const anet_lattice *lat = sim->lat;
            if ((rc = anet_sim_check_finite(sim, &err)) != ANET_OK) {
                anet_error_reset(&err);
                rc = anet_error_set(&err, ANET_ENUMERIC,
                                    "the scene's own run (%s at dt = %g, f = %g) blew up before "
                                    "T = %g (positions non-finite or beyond any physical "
                                    "distance): its dt is beyond its own stability limit there; "
                                    "use a smaller dynamics.dt or a larger activity.cutoff "
                                    "(the rows so far are in %s)",
                                    anet_stepper_type_of(sim->stepper)->name, sim->dt, f, times[ti],
                                    path);
                goto fail;
            }
            /* the nudged start, the same at every case */
            gsl_rng_free(rng);
            if ((rng = anet_rng_alloc(0x6c696d697473ULL, 1)) == NULL) {
                rc = anet_error_set(&err, ANET_ENOMEM, "out of memory");
                goto fail;
            }
            for (int i = 0; i < p.n; i++) {
                p.x0[i] = sim->x[i] + NUDGE * (2.0 * gsl_rng_uniform(rng) - 1.0);
                p.y0[i] = sim->y[i] + NUDGE * (2.0 * gsl_rng_uniform(rng) - 1.0);
            }
            p.sim = sim;
            int n_on = 0;
            for (int l = 0; l < sim->n_links; l++)
                n_on += sim->fa[sim->link_slot[l]] != 0.0;
            const double *fa = sim->n_links > 0 ? sim->fa : NULL;
            const double ls = sim->scene->activity.cutoff;
            double lam = 0.0;
            if (anet_hessian_lambda_max(lat, p.x0, p.y0, fa, ls, 3000, 1e-10, &lam) != ANET_OK) {
                rc = anet_error_set(&err, ANET_ENOMEM, "out of memory for Lanczos");
                goto fail;
            }
            for (int m = 0; m < N_METHODS; m++) {
                method_result r;
                if ((rc = run_method(&p, methods[m], lam, &r, &err)) != ANET_OK)
                    goto fail;
                lo_all = fmin(lo_all, r.predicted);
                hi_all = fmax(hi_all, r.predicted);
                if (isfinite(r.measured)) {
                    lo_all = fmin(lo_all, r.measured);
                    hi_all = fmax(hi_all, r.measured);
                }
                if ((rc = report(csv, f, times[ti], n_on, lam, methods[m], &r, &err)) != ANET_OK)
                    goto fail;
            }
        }
        anet_cli_release(scene, sim);
        scene = NULL;
        sim = NULL;
    }
    rc = anet_csv_close(csv, &err);
    csv = NULL;
    if (rc != ANET_OK)
        goto fail;
    const char *names[2] = {"limits", "limits_force"};
    const limits_charts lc = {title, forces, times, n_forces, n_times, lo_all / 1.5, hi_all * 1.5};
    if ((rc = anet_acc_charts(o.outdir, "limits", names, 2, limits_chart, &lc, &err)) != ANET_OK)
        goto fail;
    printf("wrote %s/limits.csv, limits.png/.svg, limits_force.png/.svg, limits.gp\n", o.outdir);
    gsl_rng_free(rng);
    probe_free(&p);
    return 0;
fail:
    anet_csv_close(csv, NULL);
    anet_cli_release(scene, sim);
    gsl_rng_free(rng);
    probe_free(&p);
    return anet_cli_fail(&err);
}
