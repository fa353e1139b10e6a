#include <malloc.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "render/glctx.h"

const char *anet_cli_option_value(int argc, char **argv, int *i, const char *name, int *missing)
{
    const char *a = argv[*i];
    size_t n = strlen(name);
    if (strncmp(a, name, n) != 0 || (a[n] != '=' && a[n] != '\0'))
        return NULL; /* another option: *missing stays as the caller's tests left it */
    *missing = 0;
    if (a[n] == '=')
        return a + n + 1;
    if (*i + 1 >= argc) {
        *missing = 1;
        return NULL;
    }
    return argv[++*i];
}

double anet_cli_number(const char *v)
{
    char *end = NULL;
    errno = 0;
    double x = v != NULL ? strtod(v, &end) : NAN;
    return v == NULL || end == v || *end != '\0' || errno != 0 || !isfinite(x) ? NAN : x;
}

int anet_cli_whole(const char *v, long lo, long hi, long *out)
{
    char *end = NULL;
    errno = 0;
    long x = v != NULL ? strtol(v, &end, 10) : 0;
    if (v == NULL || end == v || *end != '\0' || errno != 0 || x < lo || x > hi)
        return -1;
    *out = x;
    return 0;
}

int anet_cli_int_option(const char *opt, const char *v, long lo, long hi, long *out,
                        anet_error *err)
{
    if (anet_cli_whole(v, lo, hi, out) != 0)
        return anet_error_set(err, ANET_EUSAGE, "%s: expected an integer in [%ld, %ld], got '%s'",
                              opt, lo, hi, v ? v : "");
    return ANET_OK;
}

static int number_of(const char *opt, const char *v, double *out, anet_error *err)
{
    double x = anet_cli_number(v);
    if (isnan(x))
        return anet_error_set(err, ANET_EUSAGE, "%s: '%s' is not a number", opt, v);
    *out = x;
    return ANET_OK;
}

static int by_value(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

int anet_cli_number_list(const char *opt, const char *s, const anet_cli_list_rule *rule, double *v,
                         int *n, anet_error *err)
{
    *n = 0;
    if (s == NULL || *s == '\0')
        return anet_error_set(err, ANET_EUSAGE, "%s needs a comma-separated list of numbers", opt);
    char item[64];
    for (const char *p = s;;) {
        size_t len = strcspn(p, ",");
        double x = len < sizeof item
                       ? (memcpy(item, p, len), item[len] = '\0', anet_cli_number(item))
                       : NAN;
        if (isnan(x))
            return anet_error_set(err, ANET_EUSAGE,
                                  "%s '%s': not a comma-separated list of numbers (e.g. 0,1,2)",
                                  opt, s);
        if (rule->min_ok && x < rule->min)
            return anet_error_set(err, ANET_EUSAGE, "%s '%s': %g is below %g", opt, s, x,
                                  rule->min);
        if (*n == rule->max)
            return anet_error_set(err, ANET_EUSAGE, "%s '%s': at most %d values", opt, s,
                                  rule->max);
        v[(*n)++] = x;
        if (p[len] == '\0')
            break;
        p += len + 1;
    }
    if (!rule->sorted)
        return ANET_OK;
    qsort(v, (size_t)*n, sizeof *v, by_value);
    for (int i = 1; i < *n; i++)
        if (v[i] == v[i - 1])
            return anet_error_set(err, ANET_EUSAGE, "%s '%s': %g appears twice", opt, s, v[i]);
    return ANET_OK;
}

anet_scene *anet_cli_study_scene(int n, char **args, const char *command, anet_cli_scene_opts *o,
                                 anet_error *err)
{
    if (anet_cli_parse_scene_opts(n, args, 1, o, err) != ANET_OK)
        return NULL;
    /* the options of a run that a study does not take: refused, not ignored */
    const char *run_only = o->compare_to      ? "--compare-to"
                           : o->update_golden ? "--update-golden"
                           : o->resume        ? "--resume"
                           : o->restart       ? "--restart"
                           : o->gl            ? "--gl"
                           : o->deterministic ? "--deterministic"
                                              : NULL;
    if (run_only != NULL) {
        anet_error_set(err, ANET_EUSAGE,
                       "%s takes no %s: it is an option of `anet run` (see `anet help %s`)",
                       command, run_only, command);
        return NULL;
    }
    if (o->outdir[0] == '.' && o->outdir[1] == '\0')
        o->outdir = command;
    return anet_scene_load(o->scene_path, o->sets, o->n_sets, err);
}

int anet_cli_stage_warning(const anet_cli_scene_opts *o, const anet_sim *sim, char *buf, size_t cap)
{
    enum { MAX = 64 };
    int set[MAX] = {0}, any = 0, every = 0;
    for (int i = 0; i < o->n_sets; i++) {
        const char *k;
        size_t len;
        int stage, used = 0;
        char name[32], key[64];
        if (anet_scene_set_key(o->sets[i], &k, &len) != ANET_OK || len >= sizeof key)
            continue;
        snprintf(key, sizeof key, "%.*s", (int)len, k);
        if (strcmp(key, "protocol.[*].time") == 0)
            every = 1;
        else if (sscanf(key, "protocol.[%d].%31[a-z_]%n", &stage, name, &used) == 2 &&
                 used == (int)len && strcmp(name, "time") == 0 && stage >= 0 && stage < MAX)
            set[stage] = any = 1;
    }
    int n_stages = 0;
    for (int k = 0; k < sim->n_segments; k++)
        n_stages = sim->segments[k].stage + 1 > n_stages ? sim->segments[k].stage + 1 : n_stages;
    if (every || !any || n_stages < 2 || n_stages > MAX)
        return 0;
    int64_t kept = 0;
    char changed[256] = "", others[256] = "";
    for (int st = 0; st < n_stages; st++) {
        char *list = set[st] ? changed : others;
        size_t used = strlen(list);
        snprintf(list + used, sizeof changed - used, "%s%d", used ? ", " : "", st);
    }
    for (int k = 0; k < sim->n_segments; k++)
        if (!set[sim->segments[k].stage])
            kept += sim->segments[k].step_end - sim->segments[k].step_begin;
    if (kept == 0)
        return 0;
    snprintf(buf, cap,
             "--set changed the time of stage%s %s only: stage%s %s keep%s the scene's times "
             "(%lld of the run's %lld steps); --set 'protocol.[*].time=T' sets every stage",
             strchr(changed, ',') ? "s" : "", changed, strchr(others, ',') ? "s" : "", others,
             strchr(others, ',') ? "" : "s", (long long)kept, (long long)sim->total_steps);
    return 1;
}

int anet_cli_sets_key(const anet_cli_scene_opts *o, const char *key)
{
    for (int i = 0; i < o->n_sets; i++) {
        const char *k;
        size_t len;
        if (anet_scene_set_key(o->sets[i], &k, &len) == ANET_OK && len == strlen(key) &&
            strncmp(k, key, len) == 0)
            return 1;
    }
    return 0;
}

int anet_cli_tolerance_option(int argc, char **argv, int *i, anet_tolerance *t, anet_error *err)
{
    static const char *const names[] = {"--threshold", "--max-diff-pixels", "--max-diff-fraction",
                                        "--min-psnr"};
    if (strcmp(argv[*i], "--no-aa") == 0) {
        t->cmp.detect_aa = 0;
        return 1;
    }
    if (strcmp(argv[*i], "--pixelmatch") == 0) {
        t->cmp.rule = ANET_COMPARE_RULE_PIXELMATCH;
        return 1;
    }
    int missing = 0;
    const char *blend = anet_cli_option_value(argc, argv, i, "--blend", &missing);
    if (missing || blend != NULL) {
        for (int b = ANET_COMPARE_BLEND_WHITE;
             blend != NULL && b <= ANET_COMPARE_BLEND_CHECKERBOARD; b++)
            if (strcmp(blend, anet_compare_blend_name((anet_compare_blend)b)) == 0) {
                t->cmp.blend = (anet_compare_blend)b;
                return 1;
            }
        if (missing)
            anet_error_set(err, ANET_EUSAGE, "--blend needs a value: white or checkerboard");
        else
            anet_error_set(err, ANET_EUSAGE, "--blend %s: must be white or checkerboard", blend);
        return -1;
    }
    for (int k = 0; k < 4; k++) {
        const char *v = anet_cli_option_value(argc, argv, i, names[k], &missing);
        if (missing) {
            anet_error_set(err, ANET_EUSAGE, "%s needs a value", names[k]);
            return -1;
        }
        if (v == NULL)
            continue;
        double x = 0.0;
        if (number_of(names[k], v, &x, err) != ANET_OK)
            return -1;
        int ok = 1;
        switch (k) {
        case 0:
            ok = x >= 0.0 && x <= 1.0;
            t->cmp.threshold = x;
            break;
        case 1:
            ok = x >= 0.0 && x == floor(x) && x < 1e15;
            t->max_diff_pixels = (long)x;
            break;
        case 2:
            ok = x >= 0.0 && x <= 1.0;
            t->max_diff_fraction = x;
            break;
        default:
            t->min_psnr = x;
        }
        if (!ok) {
            static const char *const rules[] = {"a number in [0, 1]", "a whole number >= 0",
                                                "a number in [0, 1]", ""};
            anet_error_set(err, ANET_EUSAGE, "%s %s: must be %s", names[k], v, rules[k]);
            return -1;
        }
        return 1;
    }
    return 0;
}

void anet_cli_deterministic_env(void)
{
    /* 128-bit vectors: the code every x86-64 (SSE2) and AArch64 llvmpipe can
     * run, so machines with and without AVX2 run the same shader code;
     * llvmpipe itself, not softpipe or a GPU driver (docs/ci.md): EGL, the
     * default where the build has no OSMesa, would take a GPU unless told
     * to stay in software. The rasterizer thread count is left alone: it
     * does not change pixels (tested). */
    setenv("LP_NATIVE_VECTOR_WIDTH", "128", 0);
    setenv("GALLIUM_DRIVER", "llvmpipe", 0);
    setenv("LIBGL_ALWAYS_SOFTWARE", "1", 0);
}

int anet_cli_parse_scene_opts(int argc, char **argv, int run, anet_cli_scene_opts *o,
                              anet_error *err)
{
    memset(o, 0, sizeof *o);
    o->outdir = ".";
    o->tol = anet_tolerance_defaults();
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        const char *val = NULL;
        int missing = 0, tol = 0;
        if (strcmp(a, "--set") == 0 || strcmp(a, "-s") == 0) {
            if (i + 1 >= argc)
                return anet_error_set(err, ANET_EUSAGE, "%s needs KEY=VALUE", a);
            val = argv[++i];
        } else if (strncmp(a, "--set=", 6) == 0) {
            val = a + 6;
        } else if ((val = anet_cli_option_value(argc, argv, &i, "--threads", &missing)) != NULL) {
            long t = 0;
            if (strcmp(val, "auto") != 0 && anet_cli_whole(val, 1, 256, &t) != 0)
                return anet_error_set(err, ANET_EUSAGE,
                                      "--threads: expected an integer in [1, 256] or auto, got "
                                      "'%s'",
                                      val);
            if (t > 0)
                snprintf(o->threads_set, sizeof o->threads_set, "dynamics.threads=%ld", t);
            else
                snprintf(o->threads_set, sizeof o->threads_set, "dynamics.threads=\"auto\"");
            val = o->threads_set;
        } else if (missing) {
            return anet_error_set(err, ANET_EUSAGE, "%s needs a value", a);
        }
        if (val != NULL) {
            if (o->n_sets == ANET_MAX_SETS)
                return anet_error_set(err, ANET_EUSAGE, "too many --set options (at most %d)",
                                      ANET_MAX_SETS);
            o->sets[o->n_sets++] = val;
        } else if (run && (strcmp(a, "-o") == 0 || strcmp(a, "--out") == 0)) {
            if (i + 1 >= argc || argv[i + 1][0] == '\0')
                return anet_error_set(err, ANET_EUSAGE, "%s needs a directory", a);
            o->outdir = argv[++i];
            o->outdir_given = 1;
        } else if (run && strncmp(a, "--out=", 6) == 0 && a[6] != '\0') {
            o->outdir = a + 6;
            o->outdir_given = 1;
        } else if (run &&
                   (val = anet_cli_option_value(argc, argv, &i, "--resume", &missing)) != NULL) {
            if (val[0] == '\0')
                return anet_error_set(err, ANET_EUSAGE, "--resume needs the run's directory");
            o->resume = val;
        } else if (run && strcmp(a, "--restart") == 0) {
            o->restart = 1;
        } else if (run && (strcmp(a, "--quiet") == 0 || strcmp(a, "-q") == 0)) {
            o->quiet = 1;
        } else if (run && (val = anet_cli_option_value(argc, argv, &i, "--gl", &missing)) != NULL) {
            if (anet_gl_backend_find(val, "--gl", ANET_EUSAGE, err) == NULL)
                return ANET_EUSAGE;
            o->gl = val;
        } else if (missing) {
            return anet_error_set(err, ANET_EUSAGE, "%s needs a value", a);
        } else if (run && (val = anet_cli_option_value(argc, argv, &i, "--compare-to", &missing)) !=
                              NULL) {
            if (val[0] == '\0')
                return anet_error_set(err, ANET_EUSAGE, "--compare-to needs a directory");
            o->compare_to = val;
        } else if (missing) {
            return anet_error_set(err, ANET_EUSAGE, "%s needs a value", a);
        } else if (run && strcmp(a, "--update-golden") == 0) {
            o->update_golden = 1;
        } else if (run && strcmp(a, "--deterministic") == 0) {
            o->deterministic = 1;
        } else if (run && (tol = anet_cli_tolerance_option(argc, argv, &i, &o->tol, err)) != 0) {
            if (tol < 0)
                return ANET_EUSAGE;
        } else if (a[0] == '-' && a[1] != '\0') {
            return anet_error_set(err, ANET_EUSAGE, "unknown option '%s' (see `anet help`)", a);
        } else if (o->scene_path == NULL) {
            o->scene_path = a;
        } else {
            return anet_error_set(err, ANET_EUSAGE, "more than one scene given ('%s' and '%s')",
                                  o->scene_path, a);
        }
    }
    if (o->resume != NULL) {
        if (o->restart)
            return anet_error_set(err, ANET_EUSAGE,
                                  "--resume and --restart exclude each other (go on, or start "
                                  "over)");
        if (o->outdir_given && strcmp(o->outdir, o->resume) != 0)
            return anet_error_set(err, ANET_EUSAGE,
                                  "--resume %s writes into %s: -o %s says another folder",
                                  o->resume, o->resume, o->outdir);
        o->outdir = o->resume;
    }
    if (o->update_golden && o->compare_to == NULL)
        return anet_error_set(err, ANET_EUSAGE,
                              "--update-golden needs --compare-to DIR (the golden directory)");
    return ANET_OK;
}

int anet_cli_build(const char *path, const char *const *sets, int n_sets, anet_scene **scene,
                   anet_sim **sim, anet_error *err)
{
    return anet_cli_build_sized(path, sets, n_sets, scene, sim, NULL, err);
}

int anet_cli_build_sized(const char *path, const char *const *sets, int n_sets, anet_scene **scene,
                         anet_sim **sim, double *sim_bytes, anet_error *err)
{
    *sim = NULL;
    *scene = anet_scene_load(path, sets, n_sets, err);
    if (*scene == NULL)
        return err->status;
    anet_scene_note_overrides(*scene, sets, n_sets);
    /* the heap the simulation takes, as the C library counts it: the scene's
     * own text (its file's name, its comments) is left out. The C library's
     * own lazy allocations may still fall inside (a few hundred bytes). */
    struct mallinfo2 m0 = mallinfo2();
    *sim = anet_sim_alloc(*scene, err);
    struct mallinfo2 m1 = mallinfo2();
    if (sim_bytes)
        *sim_bytes = (double)(m1.uordblks + m1.hblkhd) - (double)(m0.uordblks + m0.hblkhd);
    if (*sim == NULL) {
        anet_scene_free(*scene);
        *scene = NULL;
        return err->status;
    }
    return ANET_OK;
}

void anet_cli_print_memory(double bytes, int n_nodes)
{
    if (bytes > 0)
        printf("memory: %.4g MB (%.0f bytes a node; the simulation, before outputs)\n", bytes / 1e6,
               bytes / n_nodes);
    else
        printf("memory: unknown (the C library counts no heap here: this build's malloc is a "
               "sanitizer's)\n");
}

void anet_cli_release(anet_scene *scene, anet_sim *sim)
{
    anet_sim_free(sim);
    anet_scene_free(scene);
}

int anet_cli_fail(const anet_error *err)
{
    fprintf(stderr, "anet: %s\n", err->text[0] ? err->text : anet_status_message(err->status));
    if (err->status == ANET_EUSAGE)
        fprintf(stderr, "anet: try `anet --help`\n");
    return anet_status_exit_code(err->status);
}

const char *anet_cli_command_line(int argc, char **argv)
{
    static char buf[8192];
    size_t n = 0;
    buf[0] = '\0';
    for (int i = 0; i < argc && n + 4 < sizeof buf; i++) {
        const char *a = argv[i];
        int plain = a[0] != '\0' && strpbrk(a, " \t\n'\"\\$`*?[]{}()<>|&;!#~") == NULL;
        if (i > 0)
            buf[n++] = ' ';
        if (!plain)
            buf[n++] = '\'';
        for (const char *p = a; *p && n + 6 < sizeof buf; p++) {
            if (*p == '\'' && !plain) {
                memcpy(buf + n, "'\\''", 4);
                n += 4;
            } else if (*p == '\n') {
                buf[n++] = ' ';
            } else {
                buf[n++] = *p;
            }
        }
        if (!plain)
            buf[n++] = '\'';
        buf[n] = '\0';
    }
    return buf;
}

static const char general_help[] =
    "anet " ANET_VERSION " - simulate active elastic networks\n"
    "\n"
    "usage: anet COMMAND [ARGS]   (`anet help COMMAND` explains each option)\n"
    "\n"
    "commands:\n"
    "  run [SCENE] [-o DIR] [--set KEY=VALUE]... [--threads N] [--quiet] [--gl osmesa|egl]\n"
    "      [--deterministic] [--compare-to DIR [--update-golden]] [tolerances] [--restart]\n"
    "                      run a scene (default: the built-in active-core sheet)\n"
    "  run [SCENE [--set KEY=VALUE]...] --resume DIR [--quiet] [--gl ...] [--deterministic]\n"
    "                      go on with a run that was stopped, from its checkpoint\n"
    "  info [SCENE] [--set KEY=VALUE]... [--threads N]\n"
    "                      what a scene builds, its stability limits and what it will compute\n"
    "  bench [--steps N] [--rows R] [--cols C] [--method NAME] [--threads T]\n"
    "                      speed of the force kernel and of a method's step (on T threads)\n"
    "  bench --movie       speed of filming: render, encode and the pipeline at 720p\n"
    "  bench --render [--rows R] [--cols C] [--frames N] [--steps S] [--out DIR]\n"
    "                      a big sheet's 720p frame: every link against its triangles\n"
    "  compare EXPECTED.png ACTUAL.png [--diff OUT.png] [--json] [tolerances]\n"
    "                      compare two images for CI (exit 0 same, 1 different, 2 error)\n"
    "  accuracy [SCENE] [-o DIR] [--set KEY=VALUE]... [--time T] [--frozen] [--budget N]\n"
    "                      work-precision of every method on the scene's sheet: CSV, charts\n"
    "  accuracy [SCENE] --steady [-o DIR] [--set KEY=VALUE]... [--seeds N] [--time T]\n"
    "      [--average-from T0] [--forces F1,F2,...] [--budget N]\n"
    "                      the same for the steady-state Rg, with confidence intervals\n"
    "  limits [SCENE] [-o DIR] [--set KEY=VALUE]... [--forces F,..] [--times T,..]\n"
    "      [--steps N]     measured against predicted stability limits of the explicit\n"
    "                      methods, against force and folding: CSV, charts\n"
    "  sweep [SCENE] [-o DIR] [--set KEY=VALUE]... [--vary KEY=VALUES]... [--zip]\n"
    "      [--samples N] [--seed-key KEY] [--shape-from KEY=VALUE] [--jobs N] [--quiet]\n"
    "                      the scene at every point of a grid of keys, each sampled over\n"
    "                      seeds, on every core; resumable; combined into CSV tables\n"
    "  figure ID [-o DIR] [--quick] [--jobs N] [--scenes DIR] [--set KEY=VALUE]...\n"
    "      [--plan] [--quiet]   (--list: the figures)\n"
    "                      one of the study's figures from its scenes: the sweeps it needs\n"
    "                      (resumable), its picture, its CSV and its claims checked\n"
    "  render TRAJ [SCENE] [-o DIR] [--set KEY=VALUE]... [--quiet] [--gl osmesa|egl]\n"
    "      [--deterministic]\n"
    "                      the scene's snapshots, heat maps and movie drawn again from a\n"
    "                      run's trajectory (extended XYZ or H5MD), without simulating\n"
    "  help [COMMAND]      help on a command; `anet help scene` prints the scene keys\n"
    "\n"
    "  tolerances: [--threshold T] [--no-aa] [--pixelmatch] [--blend white|checkerboard]\n"
    "              [--max-diff-pixels N] [--max-diff-fraction F] [--min-psnr DB]\n"
    "              (`anet help compare`)\n"
    "  short forms: -o = --out, -s = --set, -q = --quiet\n"
    "  --version, --help\n"
    "\n"
    "exit codes: 0 success, 1 a comparison found a difference, 2 bad input (scene,\n"
    "command line, the content of a file read), 3 numerical failure, 4 system or I/O\n"
    "failure (a file that cannot be read or written, out of memory); 128 + the signal\n"
    "when a run or sweep is stopped by one (README.md).\n";

static const char run_help[] =
    "usage: anet run [SCENE] [-o DIR] [--set KEY=VALUE]... [--threads N] [--quiet]\n"
    "                [--gl osmesa|egl]\n"
    "                [--deterministic] [--compare-to DIR [--update-golden]] [tolerances]\n"
    "                [--restart]\n"
    "       anet run [SCENE [--set KEY=VALUE]...] --resume DIR [--quiet] ...\n"
    "\n"
    "Runs SCENE (a scene file; without it, the built-in default scene: the\n"
    "active-core sheet of Mov1) and writes its outputs under DIR (default: the\n"
    "current directory), with resolved.scene: the scene with every default filled\n"
    "in, the anet version, the command line and the seeds.\n"
    "\n"
    "  -o, --out DIR         output directory (created if missing)\n"
    "  -s, --set KEY=VALUE   override a scene key, VALUE as in a scene file, e.g.\n"
    "                        --set activity.force=1.5 --set protocol.[0].time=100.0;\n"
    "                        [*] is every item: --set 'protocol.[*].time=2.0'\n"
    "  --threads N           threads of the run's force evaluations (N or auto; the\n"
    "                        scene key dynamics.threads): the same results, to the\n"
    "                        bit, for any N; auto takes every core for sheets of\n"
    "                        10000 nodes and more, one below (docs/benchmarks.md)\n"
    "  -q, --quiet           no progress line\n"
    "  --gl NAME             GL context backend of the images: osmesa or egl (default:\n"
    "                        osmesa where this build has it, else egl; listed below)\n"
    "  --deterministic       llvmpipe settings for pixels stable across machines\n"
    "                        (128-bit vectors, llvmpipe itself; docs/ci.md)\n"
    "  --compare-to DIR      after the run, compare every image output with DIR/<its\n"
    "                        file>: a table, diff images (<name>.diff.png) and an HTML\n"
    "                        report (compare-report/index.html) beside the outputs;\n"
    "                        exit 1 if any differs or has no golden\n"
    "  --update-golden       with --compare-to: write the outputs into DIR instead\n"
    "  tolerances            as for `anet compare` (see `anet help compare`)\n"
    "  --resume DIR          go on with the run in DIR from its checkpoint (without\n"
    "                        SCENE: DIR/resolved.scene; with it, it must resolve to\n"
    "                        the same scene): every CSV as the uninterrupted run's,\n"
    "                        byte for byte, every movie frame once\n"
    "  --restart             start over a run in DIR that could go on (a new run into\n"
    "                        such a folder is refused)\n"
    "\n"
    "A progress line (percent, steps/s, ETA, current Rg; with several force values\n"
    "the current f, its place among the values and its stage) goes to stderr: one\n"
    "updating line on a terminal, a line every 10% otherwise.\n"
    "\n"
    "Checkpoints (outputs.checkpoint, on by default: every 100 time units, at the\n"
    "end of every stage, and when a signal stops the run) go to DIR/checkpoint/ and\n"
    "are removed when the run completes. SIGINT, SIGTERM or SIGHUP stop the run at\n"
    "its next progress update with a checkpoint, every CSV on a whole row and the\n"
    "movie playable, exit 128 + the signal; a second signal ends it at once. After\n"
    "kill -9 or a crash of the machine, --resume goes on from the last checkpoint.\n";

static const char info_help[] =
    "usage: anet info [SCENE] [--set KEY=VALUE]... [--threads N]\n"
    "\n"
    "Builds the scene's network without running it and prints `key: value` lines:\n"
    "nodes, bonds, mean_coordination, active_links, phi, active_nodes, the\n"
    "pattern's parameter, lambda_max (largest eigenvalue of the Hessian of the\n"
    "frozen-state energy E = H + f sum|r_i - r_j| at the start, every active link\n"
    "counted ON: the worst case), lambda_max_springs (H alone), the stability\n"
    "limits dt_max_euler, dt_max_heun, dt_max_rk4 they imply, the steps, and what\n"
    "the run will compute and write; memory (the heap the simulation\n"
    "takes, and per node), threads (what dynamics.threads or --threads gives) and\n"
    "kernel (avx512 or portable).\n";

static const char compare_help[] =
    "usage: anet compare EXPECTED.png ACTUAL.png [--diff OUT.png] [--json]\n"
    "                    [--threshold T] [--no-aa] [--pixelmatch]\n"
    "                    [--blend white|checkerboard] [--max-diff-pixels N]\n"
    "                    [--max-diff-fraction F] [--min-psnr DB]\n"
    "\n"
    "Compares two PNG images (any colour type and bit depth) pixel by pixel with\n"
    "pixelmatch's perceptual colour distance (YIQ): a pixel differs when its\n"
    "distance exceeds the threshold, unless it is classed as anti-aliasing\n"
    "(counted apart; --no-aa counts them too). Prints the differing pixels, the\n"
    "largest channel difference, RMSE and PSNR; --json prints them as one JSON\n"
    "object. --diff writes an image: differing pixels red, anti-aliasing yellow,\n"
    "the rest faded.\n"
    "\n"
    "Anti-aliasing, by default, is pixelmatch's edge-pixel test in either image\n"
    "(an intermediate shade next to a solid area both images share) and a\n"
    "one-pixel displacement rule: a pixel whose colour in each image is found,\n"
    "within the threshold, within one pixel of it in the other. Rendered line art\n"
    "moves by a pixel between machines and Mesa versions; the edge test alone\n"
    "leaves about two differing pixels per pixel of length of a thin line moved\n"
    "so, the rule none, and a line moved 3 pixels or more, removed or recoloured\n"
    "still differs. So the default counts fewer pixels than pixelmatch does.\n"
    "--pixelmatch counts as pixelmatch 5 to 7 do: its edge test alone, tied\n"
    "neighbours taken in its order, so the count is pixelmatch's for the same\n"
    "threshold, --no-aa being its includeAA: true.\n"
    "\n"
    "  --threshold T          colour distance threshold in [0, 1] (default 0.1)\n"
    "  --no-aa                count anti-aliased pixels as differences\n"
    "  --pixelmatch           no displacement rule: pixelmatch's count\n"
    "  --blend white|checkerboard\n"
    "                         what pixels with alpha are blended over: white\n"
    "                         (default; pixelmatch 5 and 6) or pixelmatch 7's\n"
    "                         checkerboard (its default, so --pixelmatch --blend\n"
    "                         checkerboard is pixelmatch 7's count with alpha)\n"
    "  --max-diff-pixels N    most differing pixels allowed (default 8)\n"
    "  --max-diff-fraction F  most differing fraction of the pixels (default 0.0001)\n"
    "  --min-psnr DB          least PSNR allowed (default 30)\n"
    "\n"
    "exit: 0 within every tolerance, 1 outside one or sizes differ, 2 an error\n"
    "(missing or unreadable file, not a PNG, truncated, larger than 8192 x 8192\n"
    "pixels, --diff naming an input, bad option, output that cannot be written).\n";

static const char accuracy_help[] =
    "usage: anet accuracy [SCENE] [-o DIR] [--set KEY=VALUE]... [--time T] [--frozen]\n"
    "                     [--budget N]\n"
    "\n"
    "Runs every method (euler, heun, heun-full, rk4, rkc, backward-euler over six step sizes;\n"
    "adaptive over tolerances 1e-3 to 1e-8) on the scene's sheet to time T (default the\n"
    "run's end, at most 5) at the protocol's first force (activity.force if --set gives it)\n"
    "on one forcing realisation (activity.switching = \"events\"; with --frozen the states\n"
    "of t = 0 kept), against the adaptive method at tolerance 1e-11 stepping onto every\n"
    "switching time. Prints and writes to DIR (default ./accuracy)\n"
    "accuracy.csv (method, dt, tolerance, RMS node error at T, force evaluations, CPU and\n"
    "wall-clock seconds), the charts work_precision.png/.svg (error against force\n"
    "evaluations) and convergence.png/.svg (error against dt, fitted orders in the\n"
    "legend), drawn by gnuplot, and accuracy.gp, the script that drew them. A run stops\n"
    "after --budget force evaluations (default 2e7) and counts as failed. docs/methods.md.\n"
    "\n"
    "usage: anet accuracy [SCENE] --steady [-o DIR] [--seeds N] [--time T]\n"
    "                     [--average-from T0] [--forces F1,F2,...] [--set KEY=VALUE]...\n"
    "                     [--budget N]\n"
    "\n"
    "The steady-state error: each case runs the sheet from the scene's start to T\n"
    "(default the scene's first stage, at most 400) for each seed activity.seed = 1..N\n"
    "(default 5, 2 to 31) with events switching, so that one seed is one switching\n"
    "realisation shared by every method, and averages Rg over [T0, T] (default\n"
    "T0 = 0.9 T; both rounded to multiples of 0.2). The force is activity.force if\n"
    "--set gives it, else the protocol's first. The reference is the study's heun at\n"
    "dt = 0.01; the cases heun 0.005 and 0.02, heun-full 0.01, rk4 0.02, rkc 0.01 to\n"
    "0.2, backward-euler 0.05 to 0.2, adaptive at tolerances 1e-3 to 1e-5, and, one run\n"
    "each, the mean-field model (heun 0.01) and its quasi-static minimum (relax, until\n"
    "no force exceeds 1e-9). Per case: the mean over the seeds with its 95% interval\n"
    "(Student t), the difference from the reference paired seed by seed with its\n"
    "interval (mean-field, relax: from the reference's mean, within the reference's\n"
    "interval), force evaluations and CPU seconds summed over the seeds, and the\n"
    "speed-up over the reference; a run that becomes unstable or passes --budget fails\n"
    "its case, which is reported and skipped. Writes steady.csv, steady_runs.csv (one\n"
    "row per run), the chart steady_work_precision.png/.svg (|dRg| against force\n"
    "evaluations, the reference's half-width as a line) and steady.gp.\n"
    "--forces: instead, at each force the reference's Rg with its interval, the\n"
    "mean-field and the relax Rg, and whether each agrees within the interval:\n"
    "agreement.csv, agreement_runs.csv, the chart agreement.png/.svg (Rg against f)\n"
    "and agreement.gp.\n";

static const char limits_help[] =
    "usage: anet limits [SCENE] [-o DIR] [--set KEY=VALUE]... [--forces F1,F2,...]\n"
    "                   [--times T1,T2,...] [--steps N]\n"
    "\n"
    "Where euler, heun, heun-full and rk4 fail, measured against where they should. For\n"
    "each force f (default 0,0.5,1,2,4,6) the scene's sheet runs with its own method and\n"
    "dt and telegraph switching at f to each state time T (default 0,20,200); that state,\n"
    "its ON links frozen, is a case. Per case and method: lambda_max of the frozen-state\n"
    "Hessian (Lanczos to 1e-10), the predicted limit c / lambda_max (c = 2, rk4 2.785),\n"
    "and the measured limit, a 30-step bisection in log dt of \"fails within N steps\"\n"
    "(default 300): positions not finite, the frozen-state energy E rising in a step, or\n"
    "the run at dt ending, after the same time, more than 1e-3 b (RMS) from the run at\n"
    "dt/2 with that distance over 2^(p+2) times the next halving's (p the method's order,\n"
    "a convergent method's shrinks 2^p times): a spurious oscillation that the finer runs\n"
    "do not have. Also: the verdict at 0.95 and 1.05 times the prediction (the criterion\n"
    "that fired first), and the largest lambda_max along the probe's own trajectory.\n"
    "Prints a table and writes to DIR (default ./limits) limits.csv, the charts\n"
    "limits.png/.svg (measured against predicted, log-log, the band 0.95 .. 1.05) and\n"
    "limits_force.png/.svg (the limits against f, a panel per method, a curve per T),\n"
    "drawn by gnuplot, and limits.gp, the script that drew them. docs/methods.md.\n"
    "\n"
    "  --forces F1,F2,...  forces (K b), any order, no repeats, at most 32\n"
    "  --times T1,T2,...   state times >= 0 (gamma/K), at most 32\n"
    "  --steps N           steps each probe runs, 1 .. 1000000\n"
    "\n"
    "exit: 0 done, 2 bad command line or scene, 3 the scene's own run blew up before a\n"
    "state time, 4 an output could not be written.\n";

static const char sweep_help[] =
    "usage: anet sweep [SCENE] [-o DIR] [--set KEY=VALUE]... [--vary KEY=VALUES]...\n"
    "                  [--zip] [--samples N] [--seed-key KEY] [--shape-from KEY=VALUE]\n"
    "                  [--jobs N] [--quiet]\n"
    "\n"
    "Runs SCENE at every point of the varied keys, each point --samples times, on\n"
    "--jobs worker processes (default: every core), the costliest runs first. VALUES\n"
    "is a list V1,V2,... (scene-file values, or bare words for string keys) or a range\n"
    "FROM:TO:STEP of numbers, both ends included; several --vary give their product,\n"
    "or with --zip their values taken together. Sample s sets the seed key (default\n"
    "activity.seed) to the scene's seed + s, so sample 0 is the scene as written.\n"
    "Every run is an ordinary run of the scene with its keys set (the --set first,\n"
    "then the point's keys, then the seed) in DIR/runs/pPPPP-sSSS, with its\n"
    "resolved.scene, its outputs and its log (whose first line is the `anet run`\n"
    "command that repeats it alone); a scene without outputs.summary gets one.\n"
    "\n"
    "Resumable: a run is done once its outputs are complete and DIR/runs/X/done is\n"
    "written; Ctrl-C, SIGTERM or SIGHUP stop the runs going with their checkpoints;\n"
    "the same sweep started again into DIR (default ./sweep) skips the done runs,\n"
    "resumes the stopped ones from their checkpoints and runs the others again; a\n"
    "different one (scene, keys, values, samples, seed key: DIR/sweep.manifest) is\n"
    "refused. A failed run is recorded\n"
    "(DIR/runs/X/failed) and the others go on; the exit code is then 3.\n"
    "\n"
    "Writes DIR/sweep.csv (a row per run and stage: point, sample, the varied keys,\n"
    "the seed, then the run's summary.csv columns) and DIR/ensemble.csv (a row per\n"
    "point and stage: the samples, and the mean, standard deviation and 95 %\n"
    "interval half-width of every summary column). With outputs.state, the ensemble\n"
    "shape: each point's mean shape over its samples (their last state) in\n"
    "DIR/shapes/pPPPP.csv, each run's deviation O from it in DIR/shape.csv (from\n"
    "another point's with --shape-from KEY=VALUE, e.g. network.keep=1.0) and O's\n"
    "mean and interval on the point's last row of ensemble.csv. docs/sweeps.md.\n"
    "\n"
    "exit: 0 done, 2 bad command line or scene (nothing written), 3 some runs failed,\n"
    "4 an output could not be written.\n";

static const char figure_help[] =
    "usage: anet figure ID|all [-o DIR] [--quick] [--jobs N] [--scenes DIR]\n"
    "                   [--set KEY=VALUE]... [--plan] [--quiet]\n"
    "       anet figure --list\n"
    "\n"
    "Makes figure ID of the study (--list names them: 1, 3a, ..., mov1; all: every\n"
    "one in turn) in one command. Its parts are sweeps of the project's scene files\n"
    "(built into anet; a copy of each is written into DIR/scenes/), run into\n"
    "DIR/parts/PART (default DIR ./study, ./study-quick with --quick) on --jobs\n"
    "worker processes (default: every core). Figures share parts: 3a, 3d and 5a read\n"
    "the same four sweeps, run once.\n"
    "Resumable as anet sweep is: stopped and started again into DIR, it goes on.\n"
    "\n"
    "Once the parts are done it writes DIR/ID.png and .svg (gnuplot), DIR/ID.csv (the\n"
    "numbers behind the picture) and DIR/ID_claims.csv: each of the study's\n"
    "quantitative statements the figure tests, its value beside anet's with the 95 %\n"
    "interval over the samples, and a verdict (agrees, disagrees, cannot tell), also\n"
    "printed. docs/study.md has every figure, its command, its cost and its verdicts.\n"
    "\n"
    "--quick       the quick version: each part on a 12 x 12 sheet for 40 time units a\n"
    "              force value, with few samples (verdicts \"quick\": not a test)\n"
    "--scenes DIR  read the scene files from DIR (laid out as scenes/) instead of the\n"
    "              built-in ones: change one thing and see what moves\n"
    "--set K=V     on every run of every part (after the part's own keys)\n"
    "--plan        the runs, those done before in DIR and the node-steps left; runs nothing\n"
    "\n"
    "exit: 0 drawn, 2 bad command line or scene, 3 some runs failed (not drawn),\n"
    "4 an output could not be written; 128 + the signal when stopped.\n";

static const char bench_help[] =
    "usage: anet bench [--steps N] [--rows R] [--cols C] [--method NAME] [--threads T]\n"
    "       anet bench --movie\n"
    "       anet bench --render [--rows R] [--cols C] [--frames N] [--steps S]\n"
    "                           [--out DIR]\n"
    "\n"
    "Times the study's Heun step (or NAME) on the R x C (default 50 x 50) uniform\n"
    "sheet, phi = 0.2, telegraph switching on, single thread, and prints\n"
    "us_per_step, us_per_force_eval, us_per_switching_step, steps_per_second and\n"
    "the memory the simulation takes (as anet info).\n"
    "--threads T also times the whole step and the force evaluation by the wall\n"
    "clock on 1 and on T threads, the sheet switched between the two at every\n"
    "repetition, and prints the speed-ups, ns per node-step, whether both\n"
    "counts end with the same bits (threads_same_bits: yes; exit 3 if not), the\n"
    "memory bandwidth on 1 and T threads over arrays of the simulation's size\n"
    "(speedup_threads_memory: the ceiling of a step that waits on memory) and the\n"
    "time of one hand-over of the threads (a step pays one).\n"
    "\n"
    "--movie times filming the default scene: 300 frames of 1280 x 720 at its movie\n"
    "settings (crf 9, veryfast), wall clock, best of 3; prints render_fps, encode_fps,\n"
    "movie_fps and pipeline_over_encoder (pipeline time / encoder-alone time).\n"
    "\n"
    "--render draws the default scene's sheet made R x C (default 1000 x 1000),\n"
    "S steps in (default 200), in the movie's 1280 x 720 view, N frames (default 5)\n"
    "each way, best of 3: every link, the triangles (the links' level of detail,\n"
    "lod = \"faces\") and, where those are far under a pixel, the coarse mesh that\n"
    "lod = \"faces\" draws; prints links_fps, fine_fps, faces_fps, their ratios and\n"
    "CPU time per frame, and the frames compared; --out DIR writes them\n"
    "(docs/benchmarks.md, \"Big sheets\").\n";

static const char render_help[] =
    "usage: anet render TRAJ [SCENE] [-o DIR] [--set KEY=VALUE]... [--quiet] [--gl osmesa|egl]\n"
    "                   [--deterministic]\n"
    "\n"
    "Draws SCENE's pictures (outputs.snapshot, outputs.heatmap, outputs.movie, with\n"
    "every drawing key: colours, view, overlay, range, size, fps) from TRAJ, the\n"
    "trajectory a run of that scene wrote (outputs.trajectory: extended XYZ or H5MD,\n"
    "told apart by the file's first bytes), without simulating: change a colour, the\n"
    "camera or the frame rate with --set and draw again. Without SCENE: resolved.scene\n"
    "beside TRAJ (the run's own). The network is built from the scene and checked\n"
    "against TRAJ's (extended XYZ: its bonds file <stem>_bonds.csv; H5MD: its\n"
    "connectivity; an H5MD file is read as a run still writing it leaves it);\n"
    "each picture takes the frame nearest its time (a note says when one falls\n"
    "between frames). The stress, where a picture shows it, is computed from the\n"
    "frame's positions and link states as the run computes it.\n";

void anet_cli_gl_backends(FILE *out)
{
    fputs("GL backends (--gl) of this build:", out);
    const anet_gl_backend *b;
    for (int i = 0; (b = anet_gl_backend_at(i)) != NULL; i++)
        fprintf(out, "%s %s%s", i > 0 ? "," : "", b->name, i == 0 ? " (the default)" : "");
    fputc('\n', out);
    const char *absent = anet_gl_osmesa_absent();
    if (absent != NULL)
        fprintf(out,
                "no osmesa: %s;\n"
                "  egl draws the same pixels; for OSMesa, build anet with -DANET_OSMESA=ON\n"
                "  where Mesa still ships it (before Mesa 25.1; Debian 12: libosmesa6-dev)\n",
                absent);
}

int anet_cli_help(const char *command, FILE *out)
{
    if (command == NULL) {
        fputs(general_help, out);
        fputc('\n', out);
        anet_cli_gl_backends(out);
    } else if (strcmp(command, "run") == 0 || strcmp(command, "render") == 0) {
        fputs(strcmp(command, "run") == 0 ? run_help : render_help, out);
        fputc('\n', out);
        anet_cli_gl_backends(out);
    } else if (strcmp(command, "info") == 0)
        fputs(info_help, out);
    else if (strcmp(command, "bench") == 0)
        fputs(bench_help, out);
    else if (strcmp(command, "compare") == 0)
        fputs(compare_help, out);
    else if (strcmp(command, "accuracy") == 0)
        fputs(accuracy_help, out);
    else if (strcmp(command, "limits") == 0)
        fputs(limits_help, out);
    else if (strcmp(command, "sweep") == 0)
        fputs(sweep_help, out);
    else if (strcmp(command, "figure") == 0)
        fputs(figure_help, out);
    else if (strcmp(command, "scene") == 0)
        anet_scene_reference(out);
    else if (strcmp(command, "help") == 0)
        fputs("usage: anet help [COMMAND]\n", out);
    else
        return 1;
    return 0;
}
