/* The studies' charts (charts.h): the script, gnuplot run without a
 * shell, the images renamed into place. */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "io/csv.h"
#include "study/charts.h"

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

int anet_study_charts(const char *dir, const char *base, const char *const *names, int n,
                      anet_study_chart_fn body, const void *ctx, anet_error *err)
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
