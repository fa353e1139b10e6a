/* anet figure ID [-o DIR] [--quick] [--jobs N] [--scenes DIR] [--set KEY=VALUE]...
 *             [--plan] [--quiet]
 * anet figure all [...]   (every figure in turn)
 * anet figure --list
 *
 * The options, the progress and the claims table; the figures themselves
 * are src/study/figure.h.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli.h"
#include "study/figure.h"

static int fig_part(void *ctx, const char *name, int i, int n, anet_error *err)
{
    (void)err;
    const anet_cli_sweep_progress *p = ctx;
    if (!p->quiet)
        fprintf(stderr, "anet: figure: part %d of %d: %s\n", i + 1, n, name);
    return ANET_OK;
}

static int print_claim(void *ctx, const anet_figure_claim *c, anet_error *err)
{
    (void)ctx;
    (void)err;
    char m[80] = "-";
    if (isfinite(c->measured) && isfinite(c->ci95))
        snprintf(m, sizeof m, "%.4g +- %.2g %s", c->measured, c->ci95, c->unit);
    else if (isfinite(c->measured))
        snprintf(m, sizeof m, "%.4g %s", c->measured, c->unit);
    printf("%-12s %s\n  study: %s; anet: %s\n  %s\n", c->verdict, c->statement, c->study, m,
           c->note);
    return ANET_OK;
}

static int list(void)
{
    printf("the study's figures (anet figure ID; docs/study.md):\n");
    for (int i = 0; i < anet_figure_count(); i++)
        printf("  %-5s %s\n", anet_figure_id(i), anet_figure_title(i));
    return 0;
}

int anet_cmd_figure(int argc, char **argv)
{
    anet_error err;
    anet_error_reset(&err);
    static const char *sets[ANET_MAX_SETS];
    int n_sets = 0, quick = 0, quiet = 0, plan = 0;
    long jobs = sysconf(_SC_NPROCESSORS_ONLN);
    const char *id = NULL, *outdir = NULL, *scenes = NULL;
    int rc = ANET_OK;
    for (int i = 2; i < argc && rc == ANET_OK; i++) {
        const char *v;
        int missing = 0;
        if (strcmp(argv[i], "--list") == 0) {
            return list();
        } else if (strcmp(argv[i], "--quick") == 0) {
            quick = 1;
        } else if (strcmp(argv[i], "--quiet") == 0 || strcmp(argv[i], "-q") == 0) {
            quiet = 1;
        } else if (strcmp(argv[i], "--plan") == 0) {
            plan = 1;
        } else if ((v = anet_cli_option_value(argc, argv, &i, "--out", &missing)) != NULL ||
                   (!missing && (v = anet_cli_option_value(argc, argv, &i, "-o", &missing)))) {
            outdir = v;
        } else if (!missing &&
                   (v = anet_cli_option_value(argc, argv, &i, "--scenes", &missing)) != NULL) {
            scenes = v;
        } else if (!missing &&
                   (v = anet_cli_option_value(argc, argv, &i, "--jobs", &missing)) != NULL) {
            if (anet_cli_whole(v, 1, 4096, &jobs) != 0)
                rc = anet_error_set(&err, ANET_EUSAGE, "--jobs '%s': a whole number, 1 to 4096", v);
        } else if (!missing &&
                   ((v = anet_cli_option_value(argc, argv, &i, "--set", &missing)) != NULL ||
                    (!missing && (v = anet_cli_option_value(argc, argv, &i, "-s", &missing))))) {
            if (n_sets == ANET_MAX_SETS)
                rc = anet_error_set(&err, ANET_EUSAGE, "at most %d --set items", ANET_MAX_SETS);
            else
                sets[n_sets++] = v;
        } else if (missing) {
            rc = anet_error_set(&err, ANET_EUSAGE, "%s needs a value", argv[i]);
        } else if (argv[i][0] == '-') {
            rc = anet_error_set(&err, ANET_EUSAGE,
                                "figure: unknown option '%s' (see `anet help figure`)", argv[i]);
        } else if (id != NULL) {
            rc = anet_error_set(&err, ANET_EUSAGE, "figure: one figure at a time ('%s', then '%s')",
                                id, argv[i]);
        } else {
            id = argv[i];
        }
    }
    if (rc == ANET_OK && id == NULL)
        rc = anet_error_set(&err, ANET_EUSAGE,
                            "figure: which figure? (anet figure --list names them)");
    int figure = -1;
    const int all = rc == ANET_OK && strcmp(id, "all") == 0;
    if (rc == ANET_OK && !all && (figure = anet_figure_find(id)) < 0)
        rc = anet_error_set(&err, ANET_EUSAGE, "figure: no figure '%s' (anet figure --list)", id);
    if (rc != ANET_OK)
        return anet_cli_fail(&err);
    if (outdir == NULL)
        outdir = quick ? "study-quick" : "study";
    anet_figure_desc d = {.figure = figure,
                          .scenes_dir = scenes,
                          .sets = sets,
                          .n_sets = n_sets,
                          .quick = quick,
                          .jobs = jobs > 0 ? (int)jobs : 1,
                          .outdir = outdir,
                          .stop = anet_cli_stop_requested,
                          .run_setup = anet_cli_catch_signals_patient};
    int rank = 0;
    d.rank = &rank;
    const int first = all ? 0 : figure, last = all ? anet_figure_count() - 1 : figure;
    if (plan) {
        for (int k = first; k <= last; k++) {
            anet_sweep_plan pl;
            d.figure = k;
            if ((rc = anet_figure_estimate(&d, &pl, &err)) != ANET_OK)
                return anet_cli_fail(&err);
            printf("figure %s: %d runs, %d done before in %s, %.3g node-steps to run\n",
                   anet_figure_id(k), pl.runs, pl.done_before, outdir, pl.steps);
        }
        return 0;
    }
    anet_cli_sweep_progress p = {.quiet = quiet, .tty = isatty(2), .jobs = (int)jobs};
    anet_figure_observer obs = {&p, fig_part, anet_cli_sweep_observer(&p), print_claim};
    anet_cli_catch_signals();
    const double t0 = anet_cli_now();
    rc = ANET_OK;
    for (int k = first; k <= last && rc == ANET_OK; k++) {
        d.figure = k;
        id = anet_figure_id(k);
        if (all && rank == 0)
            printf("# figure %s: %s\n", id, anet_figure_title(k));
        rc = anet_figure_run(&d, &obs, &err);
        if (rc == ANET_OK && rank == 0 && !quiet)
            fprintf(stderr, "anet: figure %s: wrote %s/%s.png, %s.csv and %s_claims.csv (%.1f s)\n",
                    id, outdir, id, id, id, anet_cli_now() - t0);
    }
    if (rank > 0) /* rank 0 reports */
        return 0;
    return anet_cli_sweep_exit(rc, &err);
}
