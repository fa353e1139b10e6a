/* anet accuracy [SCENE] [-o DIR] [--set KEY=VALUE]... [--time T] [--frozen]
 *
 * Work-precision of every method on the scene's sheet: each method over a
 * range of step sizes (or tolerances), all on the same forcing realisation
 * (activity.switching = "events": switching times drawn once from the
 * seed; --frozen: the states of t = 0 kept, to see each method's own
 * order), against a reference from the adaptive method at tolerance 1e-11,
 * stepping onto every switching time. Error: RMS node displacement from
 * the reference at time T. Cost: force evaluations (a Hessian-vector
 * product counted as one) and CPU time. Writes accuracy.csv, the charts
 * work_precision.{png,svg} (error against force evaluations) and
 * convergence.{png,svg} (error against dt, with the fitted order of each
 * method), and the gnuplot script that drew them (docs/methods.md).
 */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli/cli.h"
#include "io/csv.h"
#include "sim/hessian.h"
#include "sim/sim.h"
#include "sim/stepper.h"

#define MAX_POINTS 8

typedef struct {
    const char *method;
    int adaptive;               /* points are tolerances */
    int n;                      /* points */
    double h[MAX_POINTS];       /* dt, or tolerance */
    double err[MAX_POINTS];     /* RMS error at T */
    long evals[MAX_POINTS];     /* force evaluations */
    double seconds[MAX_POINTS]; /* CPU time */
    double order;               /* fitted slope of log err against log dt; NAN if none */
} curve;

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* The scene with the method, dt (and tolerance) and switching law set. */
/* The force of the runs: the protocol's first value. */
static double g_force;

static int build(const anet_cli_scene_opts *o, const char *method, double dt, double tol,
                 int frozen, double t_end, anet_scene **scene, anet_sim **sim, anet_error *err)
{
    const char *sets[ANET_MAX_SETS + 6];
    char m[96], d[64], t[64], p[160];
    int n = 0;
    for (int i = 0; i < o->n_sets; i++)
        sets[n++] = o->sets[i];
    snprintf(m, sizeof m, "dynamics.method=\"%s\"", method);
    snprintf(d, sizeof d, "dynamics.dt=%.17g", dt);
    snprintf(t, sizeof t, "dynamics.tolerance=%.17g", tol);
    /* one stage: the protocol's first force for t_end */
    snprintf(p, sizeof p, "protocol=({ force = %.17g; time = %.17g; })", g_force, t_end);
    sets[n++] = m;
    sets[n++] = d;
    sets[n++] = t;
    sets[n++] = frozen ? "activity.switching=\"frozen\"" : "activity.switching=\"events\"";
    sets[n++] = p;
    return anet_cli_build(o->scene_path, sets, n, scene, sim, err);
}

/* Force evaluations a run may take before it is given up (--budget). */
static long g_budget = 20000000;

/* Runs one method to t_end; positions into (x, y) (n nodes), cost out.
 * A run that exceeds the budget stops there: its positions are NaN. */
static int run_one(const anet_cli_scene_opts *o, const char *method, double dt, double tol,
                   int frozen, double t_end, double *x, double *y, long *evals, double *secs,
                   anet_error *err)
{
    anet_scene *scene;
    anet_sim *sim;
    int rc = build(o, method, dt, tol, frozen, t_end, &scene, &sim, err);
    if (rc != ANET_OK)
        return rc;
    double c0 = cpu_now();
    sim->stepper->eval_budget = g_budget;
    int64_t total = (int64_t)llround(t_end / dt);
    while (sim->step < total && sim->stepper->force_evals < g_budget)
        anet_sim_advance(sim, sim->step + 1);
    if (sim->step < total)
        for (int i = 0; i < sim->lat->n_nodes; i++)
            sim->x[i] = sim->y[i] = NAN;
    *secs = cpu_now() - c0;
    *evals = sim->stepper->force_evals;
    memcpy(x, sim->x, (size_t)sim->lat->n_nodes * sizeof *x);
    memcpy(y, sim->y, (size_t)sim->lat->n_nodes * sizeof *y);
    anet_cli_release(scene, sim);
    return ANET_OK;
}

static double rms(const double *x, const double *y, const double *rx, const double *ry, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; i++) {
        double dx = x[i] - rx[i], dy = y[i] - ry[i];
        s += isfinite(dx) && isfinite(dy) ? dx * dx + dy * dy : INFINITY;
    }
    return sqrt(s / n);
}

/* Least-squares slope of log(err) against log(h) over the finite points
 * above the reference's own error floor. */
static double fit_order(const curve *c)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int m = 0;
    for (int k = 0; k < c->n; k++) {
        if (!(c->err[k] > 1e-12) || !isfinite(c->err[k]) || c->err[k] > 1.0)
            continue;
        double lx = log(c->h[k]), ly = log(c->err[k]);
        sx += lx;
        sy += ly;
        sxx += lx * lx;
        sxy += lx * ly;
        m++;
    }
    if (m < 2)
        return NAN;
    return (m * sxy - sx * sy) / (m * sxx - sx * sx);
}

/* gnuplot draws both charts (PNG and SVG) from the CSV into dir, through
 * temporary names renamed into place. */
static int charts(const char *dir, const curve *cv, int n_curves, const char *title,
                  anet_error *err)
{
    char gp[1200];
    snprintf(gp, sizeof gp, "%s/accuracy.gp", dir);
    anet_atomic a;
    int rc = anet_atomic_open(&a, gp, err);
    if (rc != ANET_OK)
        return rc;
    FILE *f = a.f;
    fprintf(f, "# anet accuracy: the charts of accuracy.csv (run: gnuplot accuracy.gp)\n"
               "set datafile separator ','\nset logscale xy\nset grid\nset key outside right\n"
               "set format y '10^{%%L}'\nset format x '10^{%%L}'\n");
    const char *term[2][2] = {{"pngcairo size 1000,640 font 'DejaVu Sans,11'", "png"},
                              {"svg size 1000,640 font 'DejaVu Sans,11'", "svg"}};
    for (int t = 0; t < 2; t++) {
        for (int chart = 0; chart < 2; chart++) {
            fprintf(f, "set terminal %s\nset output '%s/.%s.tmp.%s'\n", term[t][0], dir,
                    chart == 0 ? "work_precision" : "convergence", term[t][1]);
            if (chart == 0)
                fprintf(f,
                        "set title \"%s: error against cost\"\nset xlabel 'force "
                        "evaluations (a Hessian-vector product counts as one)'\n"
                        "set ylabel 'RMS node error at T (b)'\n",
                        title);
            else
                fprintf(f,
                        "set title \"%s: error against step size\"\nset xlabel 'dt "
                        "(gamma/K)'\nset ylabel 'RMS node error at T (b)'\n",
                        title);
            fprintf(f, "plot ");
            int first = 1;
            for (int c = 0; c < n_curves; c++) {
                if (chart == 1 && cv[c].adaptive)
                    continue;
                char label[96];
                if (chart == 1 && isfinite(cv[c].order))
                    snprintf(label, sizeof label, "%s (order %.2f)", cv[c].method, cv[c].order);
                else
                    snprintf(label, sizeof label, "%s", cv[c].method);
                fprintf(f,
                        "%s'%s/accuracy.csv' every ::1 using %d:(strcol(1) eq '%s' && $4 > 0 "
                        "? $4 : 1/0) with linespoints lw 2 pt %d title '%s'",
                        first ? "" : ", \\\n     ", dir, chart == 0 ? 5 : 2, cv[c].method, 5 + c,
                        label);
                first = 0;
            }
            fprintf(f, "\nunset output\n");
        }
    }
    if (ferror(f)) {
        anet_atomic_abort(&a);
        return anet_error_set(err, ANET_EIO, "%s: cannot write", gp);
    }
    if ((rc = anet_atomic_commit(&a, err)) != ANET_OK)
        return rc;
    char cmd[1400];
    snprintf(cmd, sizeof cmd, "gnuplot '%s' 2>'%s/.gnuplot.log'", gp, dir);
    int st = system(cmd);
    if (st != 0)
        return anet_error_set(err, ANET_EIO,
                              "gnuplot failed (exit %d) drawing the charts of %s/accuracy.csv; "
                              "see %s/.gnuplot.log (is gnuplot installed? "
                              "scripts/install-deps.sh installs it)",
                              st, dir, dir);
    const char *names[2] = {"work_precision", "convergence"};
    for (int c = 0; c < 2; c++)
        for (int t = 0; t < 2; t++) {
            char from[1300], to[1300];
            snprintf(from, sizeof from, "%s/.%s.tmp.%s", dir, names[c], term[t][1]);
            snprintf(to, sizeof to, "%s/%s.%s", dir, names[c], term[t][1]);
            if (rename(from, to) != 0)
                return anet_error_set(err, ANET_EIO, "%s: cannot rename to %s: %s", from, to,
                                      strerror(errno));
        }
    char log[1300];
    snprintf(log, sizeof log, "%s/.gnuplot.log", dir);
    remove(log);
    return ANET_OK;
}

int anet_cmd_accuracy(int argc, char **argv)
{
    anet_error err;
    anet_error_reset(&err);
    double t_req = 0.0;
    int frozen = 0;
    /* our own options first, the scene options after */
    char *rest[ANET_MAX_SETS * 2 + 8];
    int n_rest = 0;
    for (int i = 2; i < argc; i++) {
        if (strcmp(argv[i], "--frozen") == 0) {
            frozen = 1;
        } else if (strcmp(argv[i], "--budget") == 0 && i + 1 < argc) {
            char *end = NULL;
            double b = strtod(argv[++i], &end);
            if (*end != '\0' || !(b >= 1000.0) || b > 1e12) {
                anet_error_set(&err, ANET_EUSAGE, "--budget '%s': force evaluations, >= 1000",
                               argv[i]);
                return anet_cli_fail(&err);
            }
            g_budget = (long)b;
        } else if (strcmp(argv[i], "--time") == 0 || strncmp(argv[i], "--time=", 7) == 0) {
            const char *v = argv[i][6] == '=' ? argv[i] + 7 : i + 1 < argc ? argv[++i] : "";
            char *end = NULL;
            t_req = strtod(v, &end);
            if (end == v || *end != '\0' || !(t_req > 0.0) || !isfinite(t_req)) {
                anet_error_set(&err, ANET_EUSAGE, "--time '%s': must be a time > 0", v);
                return anet_cli_fail(&err);
            }
        } else if (n_rest < (int)(sizeof rest / sizeof rest[0])) {
            rest[n_rest++] = argv[i];
        }
    }
    anet_cli_scene_opts o;
    if (anet_cli_parse_scene_opts(n_rest, rest, 1, &o, &err) != ANET_OK)
        return anet_cli_fail(&err);
    if (o.outdir[0] == '.' && o.outdir[1] == '\0')
        o.outdir = "accuracy";

    /* the sheet as the scene builds it: the horizon, the stiffness */
    anet_scene *scene;
    anet_sim *sim;
    if (anet_cli_build(o.scene_path, o.sets, o.n_sets, &scene, &sim, &err) != ANET_OK)
        return anet_cli_fail(&err);
    double t_end = t_req > 0.0 ? t_req : fmin(5.0, sim->total_steps * sim->dt);
    g_force = sim->n_segments > 0 ? sim->segments[0].force : 0.0;
    double lam = 0.0;
    int rc = anet_sim_lambda_worst(sim, 1e-6, &lam, NULL, &err);
    int n = sim->lat->n_nodes, rows = sim->lat->rows, cols = sim->lat->cols;
    char title[160];
    snprintf(title, sizeof title, "%d x %d sheet, f = %g, %s switching, T = %g", rows, cols,
             g_force, frozen ? "frozen" : "events", t_end);
    anet_cli_release(scene, sim);
    if (rc != ANET_OK)
        return anet_cli_fail(&err);
    double *rx = malloc((size_t)n * sizeof *rx), *ry = malloc((size_t)n * sizeof *ry);
    double *x = malloc((size_t)n * sizeof *x), *y = malloc((size_t)n * sizeof *y);
    if (!rx || !ry || !x || !y) {
        anet_error_set(&err, ANET_ENOMEM, "out of memory");
        return anet_cli_fail(&err);
    }
    long ref_evals;
    double ref_secs;
    if ((rc = run_one(&o, "adaptive", fmin(0.05, t_end), 1e-11, frozen, t_end, rx, ry, &ref_evals,
                      &ref_secs, &err)) != ANET_OK)
        return anet_cli_fail(&err);
    if (!isfinite(rx[0])) {
        anet_error_set(&err, ANET_ENUMERIC,
                       "the reference (adaptive, tolerance 1e-11) did not reach T = %g within %ld "
                       "force evaluations: the sheet is too stiff for it (active bonds "
                       "collapsing, f > K b, make the active force's stiffness f/L grow without "
                       "bound); use a smaller force, a shorter --time or a larger --budget",
                       t_end, g_budget);
        return anet_cli_fail(&err);
    }
    printf("reference: adaptive at tolerance 1e-11 onto every switching time: %ld force "
           "evaluations, %.3g s\n",
           ref_evals, ref_secs);
    fflush(stdout);
    printf("lambda_max (worst case at the start): %.6g; explicit limit 2 / lambda_max = %.4g\n",
           lam, 2.0 / lam);

    /* each method's points: fixed steps from 0.8 of its limit (explicit) or
     * from 8 times the explicit limit (rkc, backward-euler) halving, and
     * tolerances 1e-3 .. 1e-8 */
    static const char *const fixed[] = {"euler", "heun", "heun-full",
                                        "rk4",   "rkc",  "backward-euler"};
    curve cv[7];
    int n_curves = 0;
    double limit = 2.0 / lam;
    for (size_t m = 0; m < sizeof fixed / sizeof *fixed; m++) {
        curve *c = &cv[n_curves++];
        memset(c, 0, sizeof *c);
        c->method = fixed[m];
        const anet_stepper_type *t = anet_stepper_lookup(fixed[m]);
        double h0 = t->stability > 0.0 ? 0.8 * t->stability / lam : 8.0 * limit;
        h0 = fmin(h0, t_end / 4.0);
        for (int k = 0; k < 6; k++)
            c->h[c->n++] = h0 / (double)(1 << k);
    }
    curve *ad = &cv[n_curves++];
    memset(ad, 0, sizeof *ad);
    ad->method = "adaptive";
    ad->adaptive = 1;
    for (int k = 0; k < 6; k++)
        ad->h[ad->n++] = pow(10.0, -3.0 - k);

    char path[1200];
    snprintf(path, sizeof path, "%s/accuracy.csv", o.outdir);
    if ((rc = anet_mkdirs(o.outdir, &err)) != ANET_OK)
        return anet_cli_fail(&err);
    anet_csv *csv = anet_csv_open(path, "method,dt,tolerance,error,force_evals,cpu_s", &err);
    if (csv == NULL)
        return anet_cli_fail(&err);
    printf("%-15s %11s %11s %12s %12s %9s\n", "method", "dt", "tolerance", "error", "force_evals",
           "cpu_s");
    for (int c = 0; c < n_curves && rc == ANET_OK; c++) {
        curve *cu = &cv[c];
        for (int k = 0; k < cu->n && rc == ANET_OK; k++) {
            double dt = cu->adaptive ? fmin(0.5, t_end) : cu->h[k];
            /* the step must divide the horizon: round it to the nearest that does */
            if (!cu->adaptive) {
                double steps = ceil(t_end / dt - 1e-9);
                dt = t_end / steps;
                cu->h[k] = dt;
            }
            rc = run_one(&o, cu->method, dt, cu->adaptive ? cu->h[k] : 1e-6, frozen, t_end, x, y,
                         &cu->evals[k], &cu->seconds[k], &err);
            if (rc != ANET_OK)
                break;
            cu->err[k] = rms(x, y, rx, ry, n);
            char tol[32] = "-";
            if (cu->adaptive)
                snprintf(tol, sizeof tol, "%.0e", cu->h[k]);
            printf("%-15s %11.4g %11s %12.4g %12ld %9.3g%s\n", cu->method,
                   cu->adaptive ? dt : cu->h[k], tol, cu->err[k], cu->evals[k], cu->seconds[k],
                   isfinite(cu->err[k]) ? "" : "  (gave up: over the budget, or unstable)");
            fflush(stdout);
            if (cu->adaptive)
                rc = anet_csv_row(csv, &err, "%s,%.10g,%.10g,%.10g,%ld,%.6g", cu->method, dt,
                                  cu->h[k], cu->err[k], cu->evals[k], cu->seconds[k]);
            else
                rc = anet_csv_row(csv, &err, "%s,%.10g,,%.10g,%ld,%.6g", cu->method, cu->h[k],
                                  cu->err[k], cu->evals[k], cu->seconds[k]);
        }
        cu->order = cu->adaptive ? NAN : fit_order(cu);
    }
    int rc2 = anet_csv_close(csv, &err);
    if (rc == ANET_OK)
        rc = rc2;
    if (rc != ANET_OK)
        return anet_cli_fail(&err);
    printf("fitted orders (error against dt):");
    for (int c = 0; c < n_curves; c++)
        if (!cv[c].adaptive)
            printf(" %s %.2f%s", cv[c].method, cv[c].order, c + 2 < n_curves ? "," : "\n");
    if ((rc = charts(o.outdir, cv, n_curves, title, &err)) != ANET_OK)
        return anet_cli_fail(&err);
    printf("wrote %s/accuracy.csv, work_precision.png/.svg, convergence.png/.svg, accuracy.gp\n",
           o.outdir);
    free(rx);
    free(ry);
    free(x);
    free(y);
    return 0;
}
