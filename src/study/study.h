/* Studies: many runs of one scene, combined into tables and charts.
 *
 * The layer above the simulation (src/sim) and the run (src/run) that the
 * measuring commands stand on: `anet accuracy` (accuracy.h: work-precision
 * of the methods; steady.h: their steady-state error), `anet limits`
 * (limits.h: measured against predicted stability limits). It owns the
 * run driver (this header), the statistics the studies share, and the
 * charts (charts.h). Like the rest of the library it never prints and
 * never exits: each study streams its rows to the caller through an
 * observer (a context and callbacks, as anet_observer), writes its CSVs and
 * charts, and returns a status with an anet_error.
 *
 * The scene is loaded once by the caller; every run is a copy of it with
 * the run's keys set (anet_study_scene), never a re-read or a re-parse.
 */
#ifndef ANET_STUDY_H
#define ANET_STUDY_H

#include "core/error.h"
#include "scene/scene.h"

/* Force evaluations a run may take before it is given up, unless its
 * description says otherwise (anet accuracy --budget). */
#define ANET_STUDY_BUDGET 20000000L

/* Relax has settled when no node's force exceeds this (K b). */
#define ANET_STUDY_RELAX_FTOL 1e-9

/* One run: the base scene with these keys set over it, its protocol one
 * stage of the given force and time, dynamics.allow_unstable on (a dt
 * beyond the predicted limit is a point of a chart: its failure is
 * measured). */
typedef struct {
    const char *method;            /* dynamics.method (a stepper's name) */
    double dt, tol;                /* dynamics.dt, dynamics.tolerance */
    anet_switching_kind switching; /* activity.switching */
    long seed;                     /* activity.seed; < 0: the scene's */
    double force;                  /* the stage's force */
    double t_end;                  /* the stage's time; relax: none (it runs until it settles) */
    double avg_from;               /* time-average Rg over [avg_from, t_end]; < 0: not */
    long budget;                   /* force evaluations before giving up; 0: ANET_STUDY_BUDGET */
} anet_study_run;

/* How a run ended. */
enum {
    ANET_STUDY_DONE,     /* reached t_end (relax: settled) */
    ANET_STUDY_UNSTABLE, /* a node went non-finite or beyond any physical distance */
    ANET_STUDY_OVER      /* passed the budget of force evaluations first */
};

/* "ok", "unstable", "over-budget": the status column of the CSVs. */
const char *anet_study_status_name(int status);

typedef struct {
    int status;     /* ANET_STUDY_* */
    long evals;     /* force evaluations, a Hessian-vector product counted as one */
    double seconds; /* CPU time */
    double wall;    /* wall-clock time */
    /* time average of Rg over the window (trapezoid rule on the run's own
     * steps) and over its first and second halves; relax: the Rg it settled
     * at, in all three; NAN unless done */
    double rg, rg_first, rg_second;
} anet_study_result;

/* The scene of run r: a copy of base with r's keys set (the protocol one
 * stage, average_from its default). NULL with err set (ANET_ENOMEM) if out
 * of memory. Free with anet_scene_free. */
anet_scene *anet_study_scene(const anet_scene *base, const anet_study_run *r, anet_error *err);

/* Runs r on base; the positions at the end into (x, y) if x is not NULL
 * (NAN unless done). ANET_OK with *res set (a run that fails numerically
 * or passes the budget is a result, not an error), or the failure to build
 * the run (unknown method, out of memory) with err set. */
int anet_study_run_one(const anet_scene *base, const anet_study_run *r, double *x, double *y,
                       anet_study_result *res, anet_error *err);

/* What the studies read of the scene's sheet, built as the scene says. */
typedef struct {
    int rows, cols;
    double total_time; /* of the whole protocol */
    double first_time; /* of its first force value; 0: none */
    double lambda;     /* lambda_max in the worst case at the start (anet_sim_lambda_worst,
                          to 1e-6), if asked for; else 0 */
} anet_study_sheet;

/* The sheet of scene into *sh (with lambda if want_lambda). ANET_OK, or
 * the failure to build it with err set. */
int anet_study_sheet_of(const anet_scene *scene, int want_lambda, anet_study_sheet *sh,
                        anet_error *err);

/* The protocol's first force value into *force (activity.force for a
 * protocol that runs none). ANET_OK, or ANET_ENOMEM with err set. */
int anet_study_first_force(const anet_scene *scene, double *force, anet_error *err);

/* Runs fn(ctx, err) in a child process (fork) and returns its status,
 * with err as the child set it: for drawing with GL in a process that
 * forks runs later. A GL driver (llvmpipe) keeps its threads and its
 * screen for the life of the process, and a child forked after that
 * inherits the screen without the threads and hangs on its first
 * picture. ANET_EIO if the child cannot be made or dies. */
int anet_study_in_child(int (*fn)(void *ctx, anet_error *err), void *ctx, anet_error *err);

/* The same in two halves, for several children at once: start fn in a
 * child (ch: its pid and the pipe its result comes through), then, once
 * it has ended (waited: its status was already reaped by the caller's
 * waitpid, given in status) or waiting for it, its result. */
typedef struct {
    int pid; /* -1 once waited for */
    int fd;
} anet_study_child;
int anet_study_child_start(int (*fn)(void *ctx, anet_error *err), void *ctx, anet_study_child *ch,
                           anet_error *err);
int anet_study_child_wait(anet_study_child *ch, int waited, int status, anet_error *err);

/* CPU seconds of the process; seconds on a monotonic clock. */
double anet_study_cpu_now(void);
double anet_study_wall_now(void);

/* RMS distance of the nodes (x, y) from (rx, ry), n nodes; infinite when a
 * coordinate is not finite. */
double anet_study_rms(const double *x, const double *y, const double *rx, const double *ry, int n);

/* The convergence order of a method: the least-squares slope of log(err)
 * against log(h) over its n points, using only those whose error is
 * finite, above 1e-12 (the reference's own floor) and at most 1 b (far
 * beyond the asymptotic regime). NAN with fewer than two such points. */
double anet_study_fit_order(const double *h, const double *err, int n);

#endif
