/* anet accuracy: what its trajectory mode (cmd_accuracy.c) and its
 * steady-state mode (accuracy_steady.c) share: one run of a method on the
 * scene's sheet, with its cost, and the gnuplot charts.
 */
#ifndef ANET_CLI_ACCURACY_H
#define ANET_CLI_ACCURACY_H

#include <stdio.h>

#include "cli/cli.h"

/* One run: the scene with these keys set over it (after the user's --set),
 * its protocol one stage of the given force and time. */
typedef struct {
    const char *method;    /* dynamics.method */
    double dt, tol;        /* dynamics.dt, dynamics.tolerance */
    const char *switching; /* activity.switching: "events", "frozen", "mean-field" */
    long seed;             /* activity.seed; < 0: the scene's */
    double force;          /* the stage's force */
    double t_end;          /* the stage's time; relax: none (it runs until it settles) */
    double avg_from;       /* time-average Rg over [avg_from, t_end]; < 0: not */
} anet_acc_run;

/* How a run ended. */
enum {
    ANET_ACC_DONE,     /* reached t_end (relax: settled) */
    ANET_ACC_UNSTABLE, /* a node went non-finite or beyond any physical distance */
    ANET_ACC_BUDGET    /* passed the budget of force evaluations first */
};

typedef struct {
    int status;     /* ANET_ACC_* */
    long evals;     /* force evaluations, a Hessian-vector product counted as one */
    double seconds; /* CPU time */
    double wall;    /* wall-clock time */
    /* time average of Rg over the window (trapezoid rule on the run's own
     * steps) and over its first and second halves; relax: the Rg it settled
     * at, in all three; NAN unless done */
    double rg, rg_first, rg_second;
} anet_acc_result;

/* Force evaluations a run may take before it is given up (--budget). */
extern long anet_acc_budget;

/* Relax has settled when no node's force exceeds this (K b). */
#define ANET_ACC_RELAX_FTOL 1e-9

/* Runs r; the positions at the end into (x, y) if x is not NULL (NAN
 * unless done). ANET_OK with *res set (a run that fails numerically or
 * passes the budget is a result, not an error), or the scene's failure
 * with err set. */
int anet_acc_run_one(const anet_cli_scene_opts *o, const anet_acc_run *r, double *x, double *y,
                     anet_acc_result *res, anet_error *err);

/* CPU seconds of the process. */
double anet_acc_cpu_now(void);

/* RMS distance of the nodes (x, y) from (rx, ry), n nodes; infinite when a
 * coordinate is not finite. */
double anet_acc_rms(const double *x, const double *y, const double *rx, const double *ry, int n);

/* The force of the runs: activity.force if the user set it with --set,
 * otherwise the protocol's first value (of sim, built from o). */
double anet_acc_force(const anet_cli_scene_opts *o, const anet_sim *sim);

/* Writes chart `chart` of a script: its settings and its plot command
 * (the terminal, output and data file separator are set). */
typedef void (*anet_acc_chart_fn)(FILE *f, int chart, const void *ctx);

/* gnuplot draws the charts names[0..n-1] of DIR/BASE.csv as PNG and SVG
 * (DIR/<name>.png, .svg, through temporary names renamed into place),
 * from the script DIR/BASE.gp, which is kept. ANET_OK, or ANET_EIO with err
 * set (naming gnuplot's log) if the script cannot be written or gnuplot
 * fails. */
int anet_acc_charts(const char *dir, const char *base, const char *const *names, int n,
                    anet_acc_chart_fn body, const void *ctx, anet_error *err);

/* The steady-state mode's settings (zero: the default). */
typedef struct {
    int seeds;       /* seeds 1..seeds */
    double t_end;    /* --time */
    double avg_from; /* --average-from; < 0: 0.9 t_end */
    double *forces;  /* --forces: the agreement sweep instead of the methods */
    int n_forces;
} anet_acc_steady_opts;

/* anet accuracy --steady: runs, prints, writes the CSVs and charts; returns
 * the exit code. */
int anet_acc_steady(const anet_cli_scene_opts *o, const anet_acc_steady_opts *s);

#endif
