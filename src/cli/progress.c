#include <math.h>
#include <signal.h>
#include <stdatomic.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli/cli.h"

/* The signal that asked the run to stop; 0: none. Atomic: the process has
 * threads (the encoder's, llvmpipe's), and two signals may reach two of
 * them at once. */
static atomic_int stop_signal;

static const int stop_signals[] = {SIGINT, SIGTERM, SIGHUP};

/* Patient (anet_cli_catch_signals_patient): later signals change nothing. */
static volatile sig_atomic_t patient;

/* The first asks to stop and gives all three their default back; a second
 * (of any of them, on any thread) ends the process at once with its own
 * default action. */
static void on_signal(int sig)
{
    int none = 0;
    const int first = atomic_compare_exchange_strong(&stop_signal, &none, sig);
    if (patient)
        return;
    struct sigaction dfl;
    memset(&dfl, 0, sizeof dfl);
    dfl.sa_handler = SIG_DFL;
    sigemptyset(&dfl.sa_mask);
    for (size_t i = 0; i < sizeof stop_signals / sizeof *stop_signals; i++)
        sigaction(stop_signals[i], &dfl, NULL);
    if (!first)
        raise(sig); /* delivered, by default, as this handler returns */
}

void anet_cli_catch_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sa.sa_flags = SA_RESTART;
    sigfillset(&sa.sa_mask); /* the handler runs alone */
    for (size_t i = 0; i < sizeof stop_signals / sizeof *stop_signals; i++)
        sigaction(stop_signals[i], &sa, NULL);
    /* a file size limit makes a write fail (EFBIG), reported, not a kill */
    signal(SIGXFSZ, SIG_IGN);
}

void anet_cli_catch_signals_patient(void)
{
    patient = 1;
    atomic_store(&stop_signal, 0);
    anet_cli_catch_signals();
}

int anet_cli_stop_requested(void)
{
    return atomic_load(&stop_signal) != 0;
}

int anet_cli_stop_signal(void)
{
    return atomic_load(&stop_signal);
}

double anet_cli_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

void anet_cli_progress_init(anet_cli_progress *p, int quiet)
{
    p->tty = isatty(STDERR_FILENO);
    p->quiet = quiet;
    p->t0 = p->last = anet_cli_now();
    p->last_decile = 0;
    p->step0 = -1; /* the step of the first update, which the rate counts from */
}

static void format_eta(char *buf, size_t cap, double s)
{
    if (!isfinite(s) || s < 0)
        snprintf(buf, cap, "?");
    else if (s < 10)
        snprintf(buf, cap, "%.1fs", s);
    else if (s < 100)
        snprintf(buf, cap, "%.0fs", s);
    else if (s < 6000)
        snprintf(buf, cap, "%.0fm%02.0fs", floor(s / 60), fmod(s, 60));
    else
        snprintf(buf, cap, "%.0fh%02.0fm", floor(s / 3600), fmod(floor(s / 60), 60));
}

int anet_cli_progress_update(void *ctx, const anet_sim *sim, int64_t step, int64_t total)
{
    anet_cli_progress *p = ctx;
    if (atomic_load(&stop_signal) != 0)
        return 1;
    if (p->quiet || total <= 0)
        return 0;
    double now = anet_cli_now();
    if (p->step0 < 0) { /* the run's start (a resumed run's is not step 0) */
        p->step0 = step;
        p->t0 = now;
    }
    int done = step >= total;
    int decile = (int)(10 * step / total);
    if (p->tty) {
        if (!done && now - p->last < 0.25)
            return 0;
    } else if (!done && decile <= p->last_decile) {
        return 0;
    }
    p->last = now;
    p->last_decile = decile;
    double el = now - p->t0, rate = step > p->step0 && el > 0 ? (step - p->step0) / el : 0.0;
    char eta[32], where[96] = "";
    format_eta(eta, sizeof eta, rate > 0 ? (total - step) / rate : NAN);
    /* a protocol of several force values: which one the run is in */
    if (sim->n_segments > 1) {
        int k = 0; /* the value the step is in (the last at the end) */
        while (k + 1 < sim->n_segments && sim->segments[k].step_end <= step)
            k++;
        const anet_segment *seg = &sim->segments[k];
        const int stages = sim->segments[sim->n_segments - 1].stage + 1;
        int n = snprintf(where, sizeof where, "  f = %-8.4g value %d/%d", seg->force,
                         seg->index + 1, sim->n_segments);
        if (stages > 1 && n > 0 && (size_t)n < sizeof where)
            snprintf(where + n, sizeof where - (size_t)n, ", stage %d/%d", seg->stage + 1, stages);
    }
    fprintf(stderr, "%s%5.1f%%  t = %-10.6g %9.0f steps/s  ETA %-8s Rg = %.6g%s%s",
            p->tty ? "\r" : "", 100.0 * step / total, step * sim->dt, rate, done ? "0s" : eta,
            anet_sim_rg(sim), where, p->tty ? (done ? "\n" : "\033[K") : "\n");
    fflush(stderr);
    return 0;
}

/* ---- a sweep's progress (anet sweep, the parts of anet figure) ---- */

static int sweep_begin(void *ctx, const anet_sweep_plan *pl, anet_error *err)
{
    (void)err;
    anet_cli_sweep_progress *p = ctx;
    p->total = pl->runs - pl->done_before;
    p->t0 = anet_cli_now();
    if (!p->quiet)
        fprintf(stderr,
                "anet: sweep: %d point%s x %d sample%s = %d runs; %d done before, %d to run "
                "(%d from their checkpoints; %.3g node-steps)\n",
                pl->points, pl->points == 1 ? "" : "s", pl->samples, pl->samples == 1 ? "" : "s",
                pl->runs, pl->done_before, p->total, pl->to_resume, pl->steps);
    if (!p->quiet && pl->ranks > 1)
        fprintf(stderr, "anet: sweep: %d MPI ranks\n", pl->ranks);
    return ANET_OK;
}

static int sweep_end(void *ctx, const anet_sweep_item *r, int done, int failed, int running,
                     anet_error *err)
{
    (void)err;
    anet_cli_sweep_progress *p = ctx;
    p->run_wall += r->wall;
    if (!r->ok)
        fprintf(stderr, "%sanet: sweep: run %s failed: %s\n", p->tty ? "\r\033[K" : "", r->name,
                r->why);
    if (p->quiet)
        return ANET_OK;
    const int finished = done + failed;
    const double elapsed = anet_cli_now() - p->t0;
    const double eta = finished > 0 ? elapsed / finished * (p->total - finished) : NAN;
    if (p->tty || finished == p->total ||
        (10 * finished) / p->total != (10 * (finished - 1)) / p->total)
        fprintf(stderr, "%ssweep: %d/%d runs ended (%d failed), %d running, %.0f s, ETA %.0f s%s",
                p->tty ? "\r\033[K" : "", finished, p->total, failed, running, elapsed, eta,
                p->tty && finished < p->total ? "" : "\n");
    return ANET_OK;
}

anet_sweep_observer anet_cli_sweep_observer(anet_cli_sweep_progress *p)
{
    return (anet_sweep_observer){p, sweep_begin, NULL, sweep_end};
}

int anet_cli_sweep_exit(int rc, const anet_error *err)
{
    if (rc == ANET_EINTR) {
        const int sig = anet_cli_stop_signal();
        fprintf(stderr, "%sanet: %s (signal %d, %s)\n", isatty(2) ? "\r\033[K" : "", err->text, sig,
                strsignal(sig));
        return 128 + sig;
    }
    return rc == ANET_OK ? 0 : anet_cli_fail(err);
}
