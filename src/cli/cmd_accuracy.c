/* anet accuracy [SCENE] [-o DIR] [--set KEY=VALUE]... [--time T] [--frozen]
 *               [--budget N]
 * anet accuracy [SCENE] --steady [--seeds N] [--time T] [--average-from T0]
 *               [--forces F1,F2,...] [-o DIR] [--set KEY=VALUE]... [--budget N]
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
 * --steady: the steady-state error instead (accuracy_steady.c).
 */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "cli/accuracy.h"
#include "core/stats.h"
#include "io/csv.h"
#include "sim/forces.h"
#include "sim/hessian.h"
#include "sim/sim.h"
#include "sim/stepper.h"

#define MAX_POINTS 8
#define MAX_FORCES 32

typedef struct {
    const char *method;
    int adaptive;               /* points are tolerances */
    int n;                      /* points */
    double h[MAX_POINTS];       /* dt, or tolerance */
    double err[MAX_POINTS];     /* RMS error at T */
    long evals[MAX_POINTS];     /* force evaluations */
    double seconds[MAX_POINTS]; /* CPU time */
    double wall[MAX_POINTS];    /* wall-clock time */
    double order;               /* fitted slope of log err against log dt; NAN if none */
} curve;

double anet_acc_cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

long anet_acc_budget = 20000000;

/* The scene of a run: the user's --set first, then the run's keys. */
static int build(const anet_cli_scene_opts *o, const anet_acc_run *r, anet_scene **scene,
                 anet_sim **sim, anet_error *err)
{
    const char *sets[ANET_MAX_SETS + 8];
    char m[96], d[64], t[64], sw[64], seed[64], p[160];
    int n = 0;
    for (int i = 0; i < o->n_sets; i++)
        sets[n++] = o->sets[i];
    snprintf(m, sizeof m, "dynamics.method=\"%s\"", r->method);
    snprintf(d, sizeof d, "dynamics.dt=%.17g", r->dt);
    snprintf(t, sizeof t, "dynamics.tolerance=%.17g", r->tol);
    snprintf(sw, sizeof sw, "activity.switching=\"%s\"", r->switching);
    /* one stage: the force for t_end */
    snprintf(p, sizeof p, "protocol=({ force = %.17g; time = %.17g; })", r->force, r->t_end);
    sets[n++] = m;
    sets[n++] = d;
    sets[n++] = t;
    sets[n++] = sw;
    sets[n++] = p;
    /* a dt beyond the predicted limit is a point of the chart: its failure is measured */
    sets[n++] = "dynamics.allow_unstable=true";
    if (r->seed >= 0) {
        snprintf(seed, sizeof seed, "activity.seed=%ld", r->seed);
        sets[n++] = seed;
    }
    return anet_cli_build(o->scene_path, sets, n, scene, sim, err);
}

/* relax: FIRE iterations until no node's force passes ANET_ACC_RELAX_FTOL
 * (looked at every 100 iterations, one force evaluation each). */
static int relax(anet_sim *sim, anet_acc_result *res, anet_error *err)
{
    int n = sim->lat->n_nodes;
    double *fx = malloc((size_t)n * sizeof *fx), *fy = malloc((size_t)n * sizeof *fy);
    if (fx == NULL || fy == NULL) {
        free(fx);
        free(fy);
        return anet_error_set(err, ANET_ENOMEM, "out of memory");
    }
    anet_stepper *st = sim->stepper;
    anet_error scratch;
    res->status = ANET_ACC_BUDGET;
    while (anet_stepper_force_evals(st) < anet_acc_budget) {
        anet_sim_advance(sim, sim->step + 100);
        anet_stepper_eval(st, sim->n_links > 0 ? sim->fa : NULL, sim->x, sim->y, fx, fy);
        if (anet_sim_check_finite(sim, &scratch) != ANET_OK) {
            res->status = ANET_ACC_UNSTABLE;
            break;
        }
        double worst = 0.0;
        for (int i = 0; i < n; i++)
            worst = fmax(worst, hypot(fx[i], fy[i]));
        if (worst <= ANET_ACC_RELAX_FTOL) {
            res->status = ANET_ACC_DONE;
            break;
        }
    }
    free(fx);
    free(fy);
    if (res->status == ANET_ACC_DONE)
        res->rg = res->rg_first = res->rg_second = anet_sim_rg(sim);
    return ANET_OK;
}

/* A time-stepping run to t_end, with Rg averaged over its window. */
static void integrate(anet_sim *sim, const anet_acc_run *r, anet_acc_result *res)
{
    int64_t total = (int64_t)llround(r->t_end / r->dt);
    int64_t k0 = r->avg_from >= 0.0 ? (int64_t)llround(r->avg_from / r->dt) : INT64_MAX;
    int64_t km = k0 < total ? k0 + (total - k0) / 2 : INT64_MAX;
    int64_t check = (int64_t)llround(1.0 / r->dt);
    if (check < 1)
        check = 1;
    double half[2] = {0.0, 0.0}, prev = k0 == 0 ? anet_sim_rg(sim) : 0.0;
    anet_error scratch;
    res->status = ANET_ACC_DONE;
    while (sim->step < total && anet_stepper_force_evals(sim->stepper) < anet_acc_budget) {
        anet_sim_advance(sim, sim->step + 1);
        if ((sim->step % check == 0 || sim->step == total) &&
            anet_sim_check_finite(sim, &scratch) != ANET_OK) {
            /* the adaptive method leaves an interval over the budget non-finite */
            res->status = anet_stepper_force_evals(sim->stepper) >= anet_acc_budget
                              ? ANET_ACC_BUDGET
                              : ANET_ACC_UNSTABLE;
            return;
        }
        if (sim->step >= k0) {
            double rg = anet_sim_rg(sim);
            if (sim->step > k0)
                half[sim->step <= km ? 0 : 1] += 0.5 * (prev + rg);
            prev = rg;
        }
    }
    if (sim->step < total) {
        res->status = ANET_ACC_BUDGET;
        return;
    }
    if (k0 < total) {
        res->rg_first = half[0] / (double)(km - k0);
        res->rg_second = half[1] / (double)(total - km);
        res->rg = (half[0] + half[1]) / (double)(total - k0);
    }
}

int anet_acc_run_one(const anet_cli_scene_opts *o, const anet_acc_run *r, double *x, double *y,
                     anet_acc_result *res, anet_error *err)
{
    anet_scene *scene;
    anet_sim *sim;
    int rc = build(o, r, &scene, &sim, err);
    if (rc != ANET_OK)
        return rc;
    *res = (anet_acc_result){ANET_ACC_DONE, 0, 0.0, 0.0, NAN, NAN, NAN};
    double c0 = anet_acc_cpu_now(), w0 = anet_cli_now();
    anet_stepper_set_eval_budget(sim->stepper, anet_acc_budget);
    if (strcmp(r->method, "relax") == 0)
        rc = relax(sim, res, err);
    else
        integrate(sim, r, res);
    res->seconds = anet_acc_cpu_now() - c0;
    res->wall = anet_cli_now() - w0;
    res->evals = anet_stepper_force_evals(sim->stepper);
    if (res->status != ANET_ACC_DONE)
        res->rg = res->rg_first = res->rg_second = NAN;
    if (x != NULL) {
        int n = sim->lat->n_nodes;
        for (int i = 0; i < n; i++) {
            x[i] = res->status == ANET_ACC_DONE ? sim->x[i] : NAN;
            y[i] = res->status == ANET_ACC_DONE ? sim->y[i] : NAN;
        }
    }
    anet_cli_release(scene, sim);
    return rc;
}

double anet_acc_force(const anet_cli_scene_opts *o, const anet_sim *sim)
{
    static const char key[] = "activity.force";
    for (int i = 0; i < o->n_sets; i++) {
        const char *s = o->sets[i];
        while (*s == ' ' || *s == '\t')
            s++;
        if (strncmp(s, key, sizeof key - 1) != 0)
            continue;
        s += sizeof key - 1;
        while (*s == ' ' || *s == '\t')
            s++;
        if (*s == '=')
            return sim->scene->activity.force;
    }
    return sim->n_segments > 0 ? sim->segments[0].force : sim->scene->activity.force;
}

double anet_acc_rms(const double *x, const double *y, const double *rx, const double *ry, int n)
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

/* Runs `gnuplot BASE.gp` in dir, without a shell, its messages into
 * dir/.gnuplot.log. */
static int run_gnuplot(const char *dir, const char *base, anet_error *err)
{
    char script[300];
    snprintf(script, sizeof script, "%s.gp", base);
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0)
        return anet_error_set(err, ANET_EIO, "cannot start gnuplot: %s", strerror(errno));
    if (pid == 0) {
        int fd = chdir(dir) == 0 ? open(".gnuplot.log", O_WRONLY | O_CREAT | O_TRUNC, 0644) : -1;
        if (fd >= 0)
            dup2(fd, 2);
        execlp("gnuplot", "gnuplot", script, (char *)NULL);
        _exit(127);
    }
    int st = 0;
    while (waitpid(pid, &st, 0) < 0)
        if (errno != EINTR)
            return anet_error_set(err, ANET_EIO, "gnuplot: %s", strerror(errno));
    if (WIFEXITED(st) && WEXITSTATUS(st) == 0)
        return ANET_OK;
    if (WIFEXITED(st) && WEXITSTATUS(st) == 127)
        return anet_error_set(err, ANET_EIO,
                              "cannot run gnuplot to draw the charts of %s/%s.csv (is it "
                              "installed? scripts/install-deps.sh installs it)",
                              dir, base);
    if (WIFEXITED(st))
        return anet_error_set(err, ANET_EIO,
                              "gnuplot failed (exit %d) drawing the charts of %s/%s.csv; see "
                              "%s/.gnuplot.log",
                              WEXITSTATUS(st), dir, base, dir);
    return anet_error_set(err, ANET_EIO,
                          "gnuplot was stopped by signal %d drawing the charts of %s/%s.csv",
                          WIFSIGNALED(st) ? WTERMSIG(st) : 0, dir, base);
}

int anet_acc_charts(const char *dir, const char *base, const char *const *names, int n,
                    anet_acc_chart_fn body, const void *ctx, anet_error *err)
{
    char gp[1200];
    snprintf(gp, sizeof gp, "%s/%s.gp", dir, base);
    anet_atomic a;
    int rc = anet_atomic_open(&a, gp, err);
    if (rc != ANET_OK)
        return rc;
    FILE *f = a.f;
    /* paths in the script are relative: gnuplot runs in dir, so no path
     * needs quoting for gnuplot, and none passes through a shell */
    fprintf(f, "# anet: the charts of %s.csv (run in its folder: gnuplot %s.gp)\n", base, base);
    const char *term[2][2] = {{"pngcairo size 1000,640 font 'DejaVu Sans,11'", "png"},
                              {"svg size 1000,640 font 'DejaVu Sans,11'", "svg"}};
    for (int t = 0; t < 2; t++)
        for (int chart = 0; chart < n; chart++) {
            /* reset keeps the terminal and output, clears the previous chart's settings */
            fprintf(f,
                    "set terminal %s\nset output '.%s.tmp.%s'\nreset\n"
                    "set datafile separator ','\nset grid\nset key outside right\n",
                    term[t][0], names[chart], term[t][1]);
            body(f, chart, ctx);
            fprintf(f, "\nunset output\n");
        }
    if (ferror(f)) {
        anet_atomic_abort(&a);
        return anet_error_set(err, ANET_EIO, "%s: cannot write", gp);
    }
    if ((rc = anet_atomic_commit(&a, err)) != ANET_OK)
        return rc;
    if ((rc = run_gnuplot(dir, base, err)) != ANET_OK)
        return rc;
    for (int c = 0; c < n; c++)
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

typedef struct {
    const char *title;
    const curve *cv;
    int n_curves;
} trajectory_charts;

/* work_precision (chart 0) and convergence (chart 1) of accuracy.csv */
static void trajectory_chart(FILE *f, int chart, const void *ctx)
{
    const trajectory_charts *tc = ctx;
    fprintf(f, "set logscale xy\nset format y '10^{%%L}'\nset format x '10^{%%L}'\n");
    if (chart == 0)
        fprintf(f,
                "set title \"%s: error against cost\"\nset xlabel 'force "
                "evaluations (a Hessian-vector product counts as one)'\n"
                "set ylabel 'RMS node error at T (b)'\n",
                tc->title);
    else
        fprintf(f,
                "set title \"%s: error against step size\"\nset xlabel 'dt "
                "(gamma/K)'\nset ylabel 'RMS node error at T (b)'\n",
                tc->title);
    fprintf(f, "plot ");
    int first = 1;
    for (int c = 0; c < tc->n_curves; c++) {
        const curve *cu = &tc->cv[c];
        if (chart == 1 && cu->adaptive)
            continue;
        char label[96];
        if (chart == 1 && isfinite(cu->order))
            snprintf(label, sizeof label, "%s (order %.2f)", cu->method, cu->order);
        else
            snprintf(label, sizeof label, "%s", cu->method);
        fprintf(f,
                "%s'accuracy.csv' every ::1 using %d:(strcol(1) eq '%s' && $4 > 0 "
                "? $4 : 1/0) with linespoints lw 2 pt %d title '%s'",
                first ? "" : ", \\\n     ", chart == 0 ? 5 : 2, cu->method, 5 + c, label);
        first = 0;
    }
}

/* v as a finite number, or NAN if it is not one (so that one range check
 * rejects both). */
static double number_or_nan(const char *v)
{
    char *end = NULL;
    errno = 0;
    double x = strtod(v, &end);
    return end == v || *end != '\0' || errno != 0 || !isfinite(x) ? NAN : x;
}

/* --forces F1,F2,...: finite numbers, at most MAX_FORCES. */
static int forces_option(const char *v, double *forces, int *n, anet_error *err)
{
    const char *p = v;
    *n = 0;
    for (;;) {
        char *end = NULL;
        errno = 0;
        double f = strtod(p, &end);
        if (end == p || errno != 0 || !isfinite(f) || *n == MAX_FORCES ||
            (*end != ',' && *end != '\0'))
            return anet_error_set(err, ANET_EUSAGE,
                                  "--forces '%s': a comma-separated list of at most %d forces, "
                                  "such as 0.5,1,2",
                                  v, MAX_FORCES);
        forces[(*n)++] = f;
        if (*end == '\0')
            return ANET_OK;
        p = end + 1;
    }
}

int anet_cmd_accuracy(int argc, char **argv)
{
    anet_error err;
    anet_error_reset(&err);
    double t_req = 0.0, avg_from = -1.0, seeds = 5.0, forces[MAX_FORCES];
    int frozen = 0, steady = 0, n_forces = 0;
    const char *steady_only = NULL; /* an option that needs --steady */
    /* our own options first, the scene options after */
    char *rest[ANET_MAX_SETS * 2 + 8];
    int n_rest = 0;
    for (int i = 2; i < argc; i++) {
        const char *v;
        int missing = 0;
        if (strcmp(argv[i], "--frozen") == 0) {
            frozen = 1;
        } else if (strcmp(argv[i], "--steady") == 0) {
            steady = 1;
        } else if ((v = anet_cli_option_value(argc, argv, &i, "--budget", &missing)) != NULL) {
            double b = number_or_nan(v);
            if (!(b >= 1000.0 && b <= 1e12)) {
                anet_error_set(&err, ANET_EUSAGE, "--budget '%s': force evaluations, >= 1000", v);
                return anet_cli_fail(&err);
            }
            anet_acc_budget = (long)b;
        } else if ((v = anet_cli_option_value(argc, argv, &i, "--time", &missing)) != NULL) {
            if (!((t_req = number_or_nan(v)) > 0.0)) {
                anet_error_set(&err, ANET_EUSAGE, "--time '%s': must be a time > 0", v);
                return anet_cli_fail(&err);
            }
        } else if ((v = anet_cli_option_value(argc, argv, &i, "--seeds", &missing)) != NULL) {
            steady_only = "--seeds";
            seeds = number_or_nan(v);
            if (!(seeds >= 2.0 && seeds <= ANET_STATS_T_MAX_DOF + 1 && seeds == floor(seeds))) {
                anet_error_set(&err, ANET_EUSAGE,
                               "--seeds '%s': a whole number of seeds, 2 to %d (the runs take "
                               "activity.seed = 1 .. N; a confidence interval needs N >= 2)",
                               v, ANET_STATS_T_MAX_DOF + 1);
                return anet_cli_fail(&err);
            }
        } else if ((v = anet_cli_option_value(argc, argv, &i, "--average-from", &missing)) !=
                   NULL) {
            steady_only = "--average-from";
            if (!((avg_from = number_or_nan(v)) >= 0.0)) {
                anet_error_set(&err, ANET_EUSAGE, "--average-from '%s': must be a time >= 0", v);
                return anet_cli_fail(&err);
            }
        } else if ((v = anet_cli_option_value(argc, argv, &i, "--forces", &missing)) != NULL) {
            steady_only = "--forces";
            if (forces_option(v, forces, &n_forces, &err) != ANET_OK)
                return anet_cli_fail(&err);
        } else if (missing) {
            anet_error_set(&err, ANET_EUSAGE, "%s needs a value", argv[i]);
            return anet_cli_fail(&err);
        } else if (n_rest < (int)(sizeof rest / sizeof rest[0])) {
            rest[n_rest++] = argv[i];
        }
    }
    if (steady && frozen) {
        anet_error_set(&err, ANET_EUSAGE,
                       "--frozen and --steady exclude each other (a steady state needs the "
                       "switching)");
        return anet_cli_fail(&err);
    }
    if (!steady && steady_only != NULL) {
        anet_error_set(&err, ANET_EUSAGE, "%s needs --steady", steady_only);
        return anet_cli_fail(&err);
    }
    anet_cli_scene_opts o;
    if (anet_cli_parse_scene_opts(n_rest, rest, 1, &o, &err) != ANET_OK)
        return anet_cli_fail(&err);
    if (o.outdir[0] == '.' && o.outdir[1] == '\0')
        o.outdir = "accuracy";
    if (steady) {
        anet_acc_steady_opts so = {(int)seeds, t_req, avg_from, forces, n_forces};
        return anet_acc_steady(&o, &so);
    }

    /* the sheet as the scene builds it: the horizon, the stiffness */
    anet_scene *scene;
    anet_sim *sim;
    if (anet_cli_build(o.scene_path, o.sets, o.n_sets, &scene, &sim, &err) != ANET_OK)
        return anet_cli_fail(&err);
    double t_end = t_req > 0.0 ? t_req : fmin(5.0, sim->total_steps * sim->dt);
    double force = anet_acc_force(&o, sim);
    double lam = 0.0;
    int rc = anet_sim_lambda_worst(sim, 1e-6, &lam, NULL, &err);
    int n = sim->lat->n_nodes, rows = sim->lat->rows, cols = sim->lat->cols;
    char title[160];
    snprintf(title, sizeof title, "%d x %d sheet, f = %g, %s switching, T = %g", rows, cols, force,
             frozen ? "frozen" : "events", t_end);
    anet_cli_release(scene, sim);
    if (rc != ANET_OK)
        return anet_cli_fail(&err);
    double *rx = malloc((size_t)n * sizeof *rx), *ry = malloc((size_t)n * sizeof *ry);
    double *x = malloc((size_t)n * sizeof *x), *y = malloc((size_t)n * sizeof *y);
    if (!rx || !ry || !x || !y) {
        anet_error_set(&err, ANET_ENOMEM, "out of memory");
        return anet_cli_fail(&err);
    }
    const char *switching = frozen ? "frozen" : "events";
    anet_acc_run ref = {"adaptive", fmin(0.05, t_end), 1e-11, switching, -1, force, t_end, -1.0};
    anet_acc_result res;
    if ((rc = anet_acc_run_one(&o, &ref, rx, ry, &res, &err)) != ANET_OK)
        return anet_cli_fail(&err);
    if (res.status != ANET_ACC_DONE) {
        anet_error_set(&err, ANET_ENUMERIC,
                       "the reference (adaptive, tolerance 1e-11) did not reach T = %g within %ld "
                       "force evaluations: the sheet is too stiff for it (active bonds "
                       "collapsing, f > K b, make the active force's stiffness f/L grow without "
                       "bound); use a smaller force, a shorter --time or a larger --budget",
                       t_end, anet_acc_budget);
        return anet_cli_fail(&err);
    }
    printf("reference: adaptive at tolerance 1e-11 onto every switching time: %ld force "
           "evaluations, %.3g s\n",
           res.evals, res.seconds);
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
    anet_csv *csv = anet_csv_open(path, "method,dt,tolerance,error,force_evals,cpu_s,wall_s", &err);
    if (csv == NULL)
        return anet_cli_fail(&err);
    printf("%-15s %11s %11s %12s %12s %9s %9s\n", "method", "dt", "tolerance", "error",
           "force_evals", "cpu_s", "wall_s");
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
            anet_acc_run r = {cu->method, dt,  cu->adaptive ? cu->h[k] : 1e-6, switching, -1, force,
                              t_end,      -1.0};
            rc = anet_acc_run_one(&o, &r, x, y, &res, &err);
            if (rc != ANET_OK)
                break;
            cu->evals[k] = res.evals;
            cu->seconds[k] = res.seconds;
            cu->wall[k] = res.wall;
            cu->err[k] = anet_acc_rms(x, y, rx, ry, n);
            char tol[32] = "-";
            if (cu->adaptive)
                snprintf(tol, sizeof tol, "%.0e", cu->h[k]);
            printf("%-15s %11.4g %11s %12.4g %12ld %9.3g %9.3g%s\n", cu->method,
                   cu->adaptive ? dt : cu->h[k], tol, cu->err[k], cu->evals[k], cu->seconds[k],
                   cu->wall[k],
                   isfinite(cu->err[k]) ? "" : "  (gave up: over the budget, or unstable)");
            fflush(stdout);
            if (cu->adaptive)
                rc = anet_csv_row(csv, &err, "%s,%.10g,%.10g,%.10g,%ld,%.6g,%.6g", cu->method, dt,
                                  cu->h[k], cu->err[k], cu->evals[k], cu->seconds[k], cu->wall[k]);
            else
                rc = anet_csv_row(csv, &err, "%s,%.10g,,%.10g,%ld,%.6g,%.6g", cu->method, cu->h[k],
                                  cu->err[k], cu->evals[k], cu->seconds[k], cu->wall[k]);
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
    static const char *const names[] = {"work_precision", "convergence"};
    trajectory_charts tc = {title, cv, n_curves};
    if ((rc = anet_acc_charts(o.outdir, "accuracy", names, 2, trajectory_chart, &tc, &err)) !=
        ANET_OK)
        return anet_cli_fail(&err);
    printf("wrote %s/accuracy.csv, work_precision.png/.svg, convergence.png/.svg, accuracy.gp\n",
           o.outdir);
    free(rx);
    free(ry);
    free(x);
    free(y);
    return 0;
}
