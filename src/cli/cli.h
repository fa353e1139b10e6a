/* The command line: the only layer that prints to the user or exits. */
#ifndef ANET_CLI_H
#define ANET_CLI_H

#include <stdio.h>

#include "compare/golden.h"
#include "core/error.h"
#include "scene/scene.h"
#include "sim/sim.h"
#include "study/sweep.h"

#define ANET_MAX_SETS 256

/* Options shared by the commands that take a scene. */
typedef struct {
    const char *scene_path; /* NULL: built-in default scene */
    const char *sets[ANET_MAX_SETS];
    int n_sets;
    const char *outdir;
    int quiet;
    /* anet run only */
    const char *gl;         /* --gl NAME: the GL backend; NULL: the default */
    const char *compare_to; /* --compare-to DIR: golden images */
    int update_golden;      /* --update-golden: write the outputs into DIR instead */
    int deterministic;      /* --deterministic: llvmpipe settings for stable pixels */
    anet_tolerance tol;     /* --threshold, --max-diff-pixels, ... */
    const char *resume;     /* --resume DIR: go on from DIR's checkpoint (outdir = DIR) */
    int restart;            /* --restart: start over a run that could go on */
    int outdir_given;       /* -o was given */
    char threads_set[40];   /* --threads N: "dynamics.threads=N", one of sets */
} anet_cli_scene_opts;

/* Parses [SCENE] [--set K=V]... [--threads N|auto] (a --set of
 * dynamics.threads) and, for anet run (run = 1), [-o DIR]
 * [--quiet] [--gl NAME] [--compare-to DIR [--update-golden]]
 * [--deterministic] [--resume DIR | --restart] and the tolerance options. Returns ANET_OK or
 * ANET_EUSAGE with err set. */
int anet_cli_parse_scene_opts(int argc, char **argv, int run, anet_cli_scene_opts *o,
                              anet_error *err);

/* The value of option name at argv[*i]: "--name=V", or "--name V" (then *i
 * moves past V); NULL if argv[*i] is not that option. When the name
 * matches, *missing says whether its value is missing (1) or not (0);
 * for another option it is left alone, so a chain of tests starting it at
 * 0 ends with it set if any matched without a value. */
const char *anet_cli_option_value(int argc, char **argv, int *i, const char *name, int *missing);

/* v as a finite number (the whole string), or NAN if it is not one (NULL
 * included), so that one range check rejects both. */
double anet_cli_number(const char *v);

/* v as a whole number (base 10, the whole string) in [lo, hi] into *out:
 * 0, or -1 if it is not one. */
int anet_cli_whole(const char *v, long lo, long hi, long *out);

/* Option opt's value v as a whole number in [lo, hi] into *out: ANET_OK, or
 * ANET_EUSAGE with err set ("OPT: expected an integer in [LO, HI], got
 * 'V'"). */
int anet_cli_int_option(const char *opt, const char *v, long lo, long hi, long *out,
                        anet_error *err);

/* What a list of numbers must be (anet_cli_number_list). */
typedef struct {
    int max;    /* at most this many values */
    int min_ok; /* each >= min */
    double min;
    int sorted; /* sorted ascending, no value twice */
} anet_cli_list_rule;

/* Option opt's value s, a comma-separated list of numbers, into v[0..*n-1]
 * by rule. ANET_OK, or ANET_EUSAGE with err naming opt, s and the fault. */
int anet_cli_number_list(const char *opt, const char *s, const anet_cli_list_rule *rule, double *v,
                         int *n, anet_error *err);

/* If argv[*i] is a tolerance option (--threshold T, --max-diff-pixels N,
 * --max-diff-fraction F, --min-psnr DB, --no-aa, --pixelmatch,
 * --blend white|checkerboard; "--opt=V" too), applies it
 * to t, moves *i past its value and returns 1; returns 0 if it is not one,
 * or -1 with err set (ANET_EUSAGE) for a missing or bad value. */
int anet_cli_tolerance_option(int argc, char **argv, int *i, anet_tolerance *t, anet_error *err);

/* The llvmpipe settings of --deterministic (docs/ci.md), put into the
 * environment before any GL context is made; settings the user gave in
 * the environment stay. */
void anet_cli_deterministic_env(void);

/* Loads a scene (path NULL: the built-in one) with its --set overrides and
 * builds its simulation. ANET_OK with *scene and *sim set (free both with
 * anet_cli_release), or the failure with err set and nothing allocated. */
int anet_cli_build(const char *path, const char *const *sets, int n_sets, anet_scene **scene,
                   anet_sim **sim, anet_error *err);

/* The `memory:` line of info and bench: the simulation's heap (from
 * anet_cli_build_sized) and per node, or "unknown" when the C library
 * counts no heap (mallinfo2 gives 0: a sanitizer's allocator serves
 * malloc). */
void anet_cli_print_memory(double bytes, int n_nodes);

/* anet_cli_build, also giving the heap the simulation took (the scene's
 * own text not counted) in *sim_bytes when sim_bytes is not NULL. */
int anet_cli_build_sized(const char *path, const char *const *sets, int n_sets, anet_scene **scene,
                         anet_sim **sim, double *sim_bytes, anet_error *err);

/* Whether o's overrides changed the time of some stages of a multi-stage
 * protocol but not of others (a quick version that left stages at full
 * length): the warning into buf, naming them and the steps they keep. */
int anet_cli_stage_warning(const anet_cli_scene_opts *o, const anet_sim *sim, char *buf,
                           size_t cap);

/* For the commands that run studies (command: "accuracy", "limits",
 * "sweep", also their default output folder): the scene options among
 * args[0..n-1] (as anet_cli_parse_scene_opts with run = 1) into o, the
 * output folder command unless -o names one, and the scene loaded once.
 * The options only `anet run` takes (--compare-to, --update-golden,
 * --resume, --restart, --gl, --deterministic) are ANET_EUSAGE. The scene
 * (free with anet_scene_free), or NULL with err set. */
anet_scene *anet_cli_study_scene(int n, char **args, const char *command, anet_cli_scene_opts *o,
                                 anet_error *err);

/* Whether one of o's --set items sets key. */
int anet_cli_sets_key(const anet_cli_scene_opts *o, const char *key);

/* Frees what anet_cli_build made; NULLs are fine. */
void anet_cli_release(anet_scene *scene, anet_sim *sim);

/* Prints "anet: <text>" to stderr and returns the exit code of the status. */
int anet_cli_fail(const anet_error *err);

/* The command line joined by spaces, shell-quoted where needed (static buffer). */
const char *anet_cli_command_line(int argc, char **argv);

/* The progress of a sweep's runs: a line when it begins, then one line,
 * updated on a terminal (else every tenth of the runs), and each failed
 * run's reason (anet sweep, each part of anet figure). */
typedef struct {
    int quiet, tty, total;
    double t0;
    double run_wall; /* the runs' own wall-clock time, summed */
    int jobs;
} anet_cli_sweep_progress;

anet_sweep_observer anet_cli_sweep_observer(anet_cli_sweep_progress *p);

/* The exit code of a sweep or figure that returned rc: 128 + the signal
 * when one stopped it (saying so: run it again to go on), else as
 * anet_cli_fail. */
int anet_cli_sweep_exit(int rc, const anet_error *err);

int anet_cmd_run(int argc, char **argv);
int anet_cmd_info(int argc, char **argv);
int anet_cmd_bench(int argc, char **argv);
/* anet bench --render (src/cli/bench_render.c): argv as anet_cmd_bench's. */
int anet_cli_bench_render(int argc, char **argv);
int anet_cmd_compare(int argc, char **argv);
int anet_cmd_accuracy(int argc, char **argv);
int anet_cmd_limits(int argc, char **argv);
int anet_cmd_sweep(int argc, char **argv);
int anet_cmd_render(int argc, char **argv);
int anet_cmd_figure(int argc, char **argv);

/* Help of one command (NULL: general help) to out; nonzero if unknown. */
int anet_cli_help(const char *command, FILE *out);

/* "GL backends (--gl) of this build: ..." to out: the default first, and
 * when OSMesa is not among them, why (`anet --version`, the help). */
void anet_cli_gl_backends(FILE *out);

/* Progress line on stderr: updating on a terminal, every 10% otherwise. */
typedef struct {
    int tty, quiet;
    double t0, last;
    int last_decile;
    long long step0;
} anet_cli_progress;

void anet_cli_progress_init(anet_cli_progress *p, int quiet);

/* SIGINT, SIGTERM and SIGHUP ask the run to stop at its next progress
 * update (anet_cli_progress_update then returns nonzero); a second one ends
 * the process at once. SIGXFSZ is ignored, so a file size limit is a write
 * error. */
void anet_cli_catch_signals(void);

/* As anet_cli_catch_signals, but every later signal only repeats the
 * request (for a sweep's runs, which may get a signal from the terminal
 * and another from the sweep): the process is not ended at once. */
void anet_cli_catch_signals_patient(void);

/* Whether a caught signal asked to stop. */
int anet_cli_stop_requested(void);

/* The signal that asked to stop, or 0. */
int anet_cli_stop_signal(void);

/* An anet_progress_fn (ctx: anet_cli_progress); nonzero once a caught
 * signal asks to stop. */
int anet_cli_progress_update(void *ctx, const anet_sim *sim, int64_t step, int64_t total);

/* Seconds on a monotonic clock. */
double anet_cli_now(void);

#endif
