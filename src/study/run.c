/* The studies' run driver: one run of a method on the scene's sheet, with
 * its cost, and the statistics the studies share (study.h). */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include "sim/sim.h"
#include "sim/stepper.h"
#include "study/study.h"

const char *anet_study_status_name(int status)
{
    static const char *const names[] = {"ok", "unstable", "over-budget"};
    return status >= 0 && status <= ANET_STUDY_OVER ? names[status] : "?";
}

static double clock_now(clockid_t id)
{
    struct timespec ts;
    clock_gettime(id, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

double anet_study_cpu_now(void)
{
    return clock_now(CLOCK_PROCESS_CPUTIME_ID);
}

double anet_study_wall_now(void)
{
    return clock_now(CLOCK_MONOTONIC);
}

anet_scene *anet_study_scene(const anet_scene *base, const anet_study_run *r, anet_error *err)
{
    anet_scene *s = malloc(sizeof *s);
    if (s == NULL) {
        anet_error_set(err, ANET_ENOMEM, "out of memory");
        return NULL;
    }
    memcpy(s, base, sizeof *s);
    snprintf(s->dynamics.method, sizeof s->dynamics.method, "%s", r->method);
    s->dynamics.dt = r->dt;
    s->dynamics.tolerance = r->tol;
    s->dynamics.allow_unstable = 1;
    s->activity.switching = r->switching;
    if (r->seed >= 0)
        s->activity.seed = (uint64_t)r->seed;
    /* one stage: the force for t_end; the base's stages (and their lists,
     * which it owns) are not part of the copy */
    s->n_stages = 1;
    s->stages[0] = (anet_scene_stage){.kind = ANET_FORCE_VALUE,
                                      .value = r->force,
                                      .time = r->t_end,
                                      .average_from = 0.9 * r->t_end};
    return s;
}

/* The largest force on a node at the run's current state (one force
 * evaluation, counted). */
static double max_force(anet_sim *sim, double *fx, double *fy)
{
    anet_stepper_eval(sim->stepper, sim->n_links > 0 ? sim->fa : NULL, sim->x, sim->y, fx, fy);
    double worst = 0.0;
    for (int i = 0; i < sim->lat->n_nodes; i++)
        worst = fmax(worst, hypot(fx[i], fy[i]));
    return worst;
}

/* relax: FIRE iterations until no node's force passes ANET_STUDY_RELAX_FTOL
 * (looked at every 100 iterations, one force evaluation each). */
static int relax(anet_sim *sim, long budget, anet_study_result *res, anet_error *err)
{
    int n = sim->lat->n_nodes;
    double *fx = malloc((size_t)n * sizeof *fx), *fy = malloc((size_t)n * sizeof *fy);
    if (fx == NULL || fy == NULL) {
        free(fx);
        free(fy);
        return anet_error_set(err, ANET_ENOMEM, "out of memory");
    }
    anet_error scratch;
    res->status = ANET_STUDY_OVER;
    int rc = ANET_OK;
    while (anet_stepper_force_evals(sim->stepper) < budget) {
        if ((rc = anet_sim_advance(sim, sim->step + 100)) == ANET_ENOMEM) {
            anet_error_set(err, rc, "out of memory");
            break;
        }
        double worst = max_force(sim, fx, fy);
        if (rc != ANET_OK || anet_sim_check_finite(sim, &scratch) != ANET_OK) {
            rc = ANET_OK;
            res->status = ANET_STUDY_UNSTABLE;
            break;
        }
        if (worst <= ANET_STUDY_RELAX_FTOL) {
            res->status = ANET_STUDY_DONE;
            break;
        }
    }
    free(fx);
    free(fy);
    if (res->status == ANET_STUDY_DONE)
        res->rg = res->rg_first = res->rg_second = anet_sim_rg(sim);
    return rc;
}

/* A time-stepping run to t_end, with Rg averaged over its window. ANET_OK
 * (a numerical failure is a result), or ANET_ENOMEM with err set. */
static int integrate(anet_sim *sim, const anet_study_run *r, long budget, anet_study_result *res,
                     anet_error *err)
{
    int64_t total = (int64_t)llround(r->t_end / r->dt);
    int64_t k0 = r->avg_from >= 0.0 ? (int64_t)llround(r->avg_from / r->dt) : INT64_MAX;
    int64_t km = k0 < total ? k0 + (total - k0) / 2 : INT64_MAX;
    int64_t check = (int64_t)llround(1.0 / r->dt);
    if (check < 1)
        check = 1;
    double half[2] = {0.0, 0.0}, prev = k0 == 0 ? anet_sim_rg(sim) : 0.0;
    anet_error scratch;
    res->status = ANET_STUDY_DONE;
    while (sim->step < total && anet_stepper_force_evals(sim->stepper) < budget) {
        int rc = anet_sim_advance(sim, sim->step + 1);
        if (rc == ANET_ENOMEM)
            return anet_error_set(err, rc, "out of memory");
        if (rc != ANET_OK || ((sim->step % check == 0 || sim->step == total) &&
                              anet_sim_check_finite(sim, &scratch) != ANET_OK)) {
            /* the adaptive method gives an interval over the budget up */
            res->status = anet_stepper_force_evals(sim->stepper) >= budget ? ANET_STUDY_OVER
                                                                           : ANET_STUDY_UNSTABLE;
            return ANET_OK;
        }
        if (sim->step >= k0) {
            double rg = anet_sim_rg(sim);
            if (sim->step > k0)
                half[sim->step <= km ? 0 : 1] += 0.5 * (prev + rg);
            prev = rg;
        }
    }
    if (sim->step < total) {
        res->status = ANET_STUDY_OVER;
        return ANET_OK;
    }
    if (k0 < total) {
        res->rg_first = half[0] / (double)(km - k0);
        res->rg_second = half[1] / (double)(total - km);
        res->rg = (half[0] + half[1]) / (double)(total - k0);
    }
    return ANET_OK;
}

int anet_study_run_one(const anet_scene *base, const anet_study_run *r, double *x, double *y,
                       anet_study_result *res, anet_error *err)
{
    anet_scene *scene = anet_study_scene(base, r, err);
    if (scene == NULL)
        return err->status;
    anet_sim *sim = anet_sim_alloc(scene, err);
    if (sim == NULL) {
        anet_scene_free(scene);
        return err->status;
    }
    const long budget = r->budget > 0 ? r->budget : ANET_STUDY_BUDGET;
    *res = (anet_study_result){ANET_STUDY_DONE, 0, 0.0, 0.0, NAN, NAN, NAN};
    double c0 = anet_study_cpu_now(), w0 = anet_study_wall_now();
    anet_stepper_set_eval_budget(sim->stepper, budget);
    int rc = ANET_OK;
    if (strcmp(r->method, "relax") == 0)
        rc = relax(sim, budget, res, err);
    else
        rc = integrate(sim, r, budget, res, err);
    res->seconds = anet_study_cpu_now() - c0;
    res->wall = anet_study_wall_now() - w0;
    res->evals = anet_stepper_force_evals(sim->stepper);
    if (res->status != ANET_STUDY_DONE)
        res->rg = res->rg_first = res->rg_second = NAN;
    if (x != NULL) {
        int n = sim->lat->n_nodes;
        for (int i = 0; i < n; i++) {
            x[i] = res->status == ANET_STUDY_DONE ? sim->x[i] : NAN;
            y[i] = res->status == ANET_STUDY_DONE ? sim->y[i] : NAN;
        }
    }
    anet_sim_free(sim);
    anet_scene_free(scene);
    return rc;
}

int anet_study_sheet_of(const anet_scene *scene, int want_lambda, anet_study_sheet *sh,
                        anet_error *err)
{
    anet_sim *sim = anet_sim_alloc(scene, err);
    if (sim == NULL)
        return err->status;
    *sh = (anet_study_sheet){.rows = sim->lat->rows,
                             .cols = sim->lat->cols,
                             .total_time = (double)sim->total_steps * sim->dt};
    if (sim->n_segments > 0)
        sh->first_time =
            (double)(sim->segments[0].step_end - sim->segments[0].step_begin) * sim->dt;
    int rc = want_lambda ? anet_sim_lambda_worst(sim, 1e-6, &sh->lambda, NULL, err) : ANET_OK;
    anet_sim_free(sim);
    return rc;
}

int anet_study_first_force(const anet_scene *scene, double *force, anet_error *err)
{
    double *forces = NULL;
    int *stage_of = NULL, n = 0;
    if (anet_scene_forces(scene, &forces, &stage_of, &n) != ANET_OK)
        return anet_error_set(err, ANET_ENOMEM, "out of memory");
    *force = n > 0 ? forces[0] : scene->activity.force;
    free(forces);
    free(stage_of);
    return ANET_OK;
}

double anet_study_rms(const double *x, const double *y, const double *rx, const double *ry, int n)
{
    double s = 0.0;
    for (int i = 0; i < n; i++) {
        double dx = x[i] - rx[i], dy = y[i] - ry[i];
        s += isfinite(dx) && isfinite(dy) ? dx * dx + dy * dy : INFINITY;
    }
    return sqrt(s / n);
}

double anet_study_fit_order(const double *h, const double *err, int n)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    int m = 0;
    for (int k = 0; k < n; k++) {
        if (!(err[k] > 1e-12) || !isfinite(err[k]) || err[k] > 1.0)
            continue;
        double lx = log(h[k]), ly = log(err[k]);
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

int anet_study_child_start(int (*fn)(void *ctx, anet_error *err), void *ctx, anet_study_child *ch,
                           anet_error *err)
{
    int fd[2];
    if (pipe(fd) != 0)
        return anet_error_set(err, ANET_EIO, "cannot make a pipe: %s", strerror(errno));
    fflush(NULL);
    const pid_t pid = fork();
    if (pid < 0) {
        close(fd[0]);
        close(fd[1]);
        return anet_error_set(err, ANET_EIO, "cannot fork: %s", strerror(errno));
    }
    if (pid == 0) {
        close(fd[0]);
        anet_error e;
        anet_error_reset(&e);
        e.status = fn(ctx, &e);
        const char *p = (const char *)&e;
        for (size_t n = 0; n < sizeof e;) {
            const ssize_t w = write(fd[1], p + n, sizeof e - n);
            if (w <= 0 && errno != EINTR)
                _exit(1);
            n += w > 0 ? (size_t)w : 0;
        }
        fflush(NULL);
        _exit(0);
    }
    close(fd[1]);
    ch->pid = pid;
    ch->fd = fd[0];
    return ANET_OK;
}

int anet_study_child_wait(anet_study_child *ch, int waited, int status, anet_error *err)
{
    anet_error e;
    size_t got = 0;
    while (got < sizeof e) {
        const ssize_t r = read(ch->fd, (char *)&e + got, sizeof e - got);
        if (r == 0 || (r < 0 && errno != EINTR))
            break;
        got += r > 0 ? (size_t)r : 0;
    }
    close(ch->fd);
    int st = status;
    if (!waited)
        while (waitpid(ch->pid, &st, 0) < 0 && errno == EINTR)
            ;
    ch->pid = -1;
    if (got < sizeof e)
        return anet_error_set(err, ANET_EIO, "a child process ended without its result (%s %d)",
                              WIFSIGNALED(st) ? "signal" : "exit",
                              WIFSIGNALED(st) ? WTERMSIG(st) : WEXITSTATUS(st));
    if (e.status != ANET_OK && err != NULL)
        *err = e;
    return e.status;
}

int anet_study_in_child(int (*fn)(void *ctx, anet_error *err), void *ctx, anet_error *err)
{
    anet_study_child ch;
    const int rc = anet_study_child_start(fn, ctx, &ch, err);
    return rc != ANET_OK ? rc : anet_study_child_wait(&ch, 0, 0, err);
}
