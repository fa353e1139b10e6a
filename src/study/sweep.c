/* Sweeps (sweep.h): the points, the worker processes, the records that
 * make a sweep resumable, and the combined tables. */
#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <gsl/gsl_cdf.h>

#include "core/team.h"
#include "io/csv.h"
#include "io/png.h"
#include "io/table.h"
#include "render/render.h"
#include "run/images.h"
#include "run/run.h"
#include "sim/sim.h"
#include "study/charts.h"
#include "study/sweep.h"

#include "core/team.h"

#define PATH 1400

/* ---- axes ---------------------------------------------------------------- */

void anet_sweep_axis_free(anet_sweep_axis *ax)
{
    for (int i = 0; ax->values != NULL && i < ax->n; i++)
        free(ax->values[i]);
    free(ax->values);
    ax->values = NULL;
    ax->n = 0;
}

static int add_value(anet_sweep_axis *ax, const char *v, size_t len, const char *spec,
                     anet_error *err)
{
    if (ax->n == ANET_SWEEP_MAX_VALUES)
        return anet_error_set(err, ANET_EUSAGE, "--vary '%s': more than %d values", spec,
                              ANET_SWEEP_MAX_VALUES);
    if (ax->n % 16 == 0) {
        char **grown = realloc(ax->values, (size_t)(ax->n + 16) * sizeof *grown);
        if (grown == NULL)
            return anet_error_set(err, ANET_ENOMEM, "out of memory");
        ax->values = grown;
    }
    char *copy = malloc(len + 1);
    if (copy == NULL)
        return anet_error_set(err, ANET_ENOMEM, "out of memory");
    memcpy(copy, v, len);
    copy[len] = '\0';
    ax->values[ax->n++] = copy;
    return ANET_OK;
}

/* FROM:TO:STEP, both ends included. */
static int parse_range(const char *v, const char *spec, anet_sweep_axis *ax, anet_error *err)
{
    double x[3];
    const char *p = v;
    for (int i = 0; i < 3; i++) {
        char *end = NULL;
        errno = 0;
        x[i] = strtod(p, &end);
        while (end != NULL && isspace((unsigned char)*end))
            end++;
        if (end == p || errno != 0 || !isfinite(x[i]) || *end != (i < 2 ? ':' : '\0'))
            return anet_error_set(err, ANET_EUSAGE,
                                  "--vary '%s': a range is FROM:TO:STEP, three numbers (such as "
                                  "0:1.2:0.1)",
                                  spec);
        p = end + 1;
    }
    const double from = x[0], to = x[1], step = x[2];
    double span = (to - from) / step;
    if (step == 0.0 || !(span > -1e-9))
        return anet_error_set(err, ANET_EUSAGE,
                              "--vary '%s': the range from %g to %g in steps of %g is empty", spec,
                              from, to, step);
    if (span + 1.0 > ANET_SWEEP_MAX_VALUES)
        return anet_error_set(err, ANET_EUSAGE, "--vary '%s': more than %d values", spec,
                              ANET_SWEEP_MAX_VALUES);
    int n = (int)floor(span + 1e-9) + 1;
    for (int k = 0; k < n; k++) {
        char num[40];
        int len = snprintf(num, sizeof num, "%.12g", from + k * step);
        int rc = add_value(ax, num, (size_t)len, spec, err);
        if (rc != ANET_OK)
            return rc;
    }
    return ANET_OK;
}

/* V1,V2,...: commas inside quotes or brackets belong to the value. */
static int parse_list(const char *v, const char *spec, anet_sweep_axis *ax, anet_error *err)
{
    const char *p = v;
    for (;;) {
        int depth = 0, quoted = 0;
        const char *q = p;
        for (; *q != '\0' && (quoted || depth > 0 || *q != ','); q++) {
            if (*q == '"')
                quoted = !quoted;
            else if (!quoted && (*q == '[' || *q == '(' || *q == '{'))
                depth++;
            else if (!quoted && (*q == ']' || *q == ')' || *q == '}'))
                depth--;
        }
        const char *b = p, *e = q;
        while (b < e && isspace((unsigned char)*b))
            b++;
        while (e > b && isspace((unsigned char)e[-1]))
            e--;
        if (b == e)
            return anet_error_set(err, ANET_EUSAGE, "--vary '%s': an empty value", spec);
        int rc = add_value(ax, b, (size_t)(e - b), spec, err);
        if (rc != ANET_OK)
            return rc;
        if (*q == '\0')
            return ANET_OK;
        p = q + 1;
    }
}

int anet_sweep_axis_parse(const char *spec, anet_sweep_axis *ax, anet_error *err)
{
    memset(ax, 0, sizeof *ax);
    const char *k;
    size_t len;
    if (anet_scene_set_key(spec, &k, &len) != ANET_OK)
        return anet_error_set(err, ANET_EUSAGE,
                              "--vary '%s': expected KEY=VALUES (a list V1,V2,... or a range "
                              "FROM:TO:STEP)",
                              spec);
    if (len >= sizeof ax->key)
        return anet_error_set(err, ANET_EUSAGE, "--vary '%s': the key is too long", spec);
    memcpy(ax->key, k, len);
    ax->key[len] = '\0';
    const char *v = strchr(spec, '=') + 1;
    while (isspace((unsigned char)*v))
        v++;
    int range = strchr(v, ':') != NULL && strpbrk(v, ",\"[({") == NULL;
    int rc = range ? parse_range(v, spec, ax, err) : parse_list(v, spec, ax, err);
    if (rc != ANET_OK)
        anet_sweep_axis_free(ax);
    return rc;
}

/* ---- the sweep's plan ---------------------------------------------------- */

typedef struct {
    int point, sample;
    double cost; /* node-steps */
    uint64_t seed;
    char name[32];
    int done;
    double o; /* its deviation O from the reference mean shape; NAN: none */
} run_info;

typedef struct {
    const anet_sweep_desc *d;
    const char *seed_key;
    int points, runs;
    run_info *run;
    const char **sets; /* scratch: the sets of one run */
    int extra_summary; /* the scene has no summary output: the sweep adds one */
    char summary[ANET_PATH_MAX];
    char state[ANET_PATH_MAX]; /* the runs' state file ("": none, no shapes) */
    int shape_axis;            /* shape_from: its axis and value index; -1: none */
    int shape_value;
    double *rg, *rg_ci; /* per point: rg_mean's mean and half-width at its last row (charts) */
} sweep;

/* The axis value of point p on axis a. */
static const char *value_of(const sweep *sw, int p, int a)
{
    const anet_sweep_axis *ax = sw->d->axes;
    if (sw->d->zip)
        return ax[a].values[p];
    int stride = 1;
    for (int b = sw->d->n_axes - 1; b > a; b--)
        stride *= ax[b].n;
    return ax[a].values[(p / stride) % ax[a].n];
}

/* The --set items of run r (seed_set: its buffer) into sw->sets; their count. */
static int sets_of(const sweep *sw, int r, char (*axis_sets)[600], char *seed_set, size_t n)
{
    const anet_sweep_desc *d = sw->d;
    int k = 0;
    for (int i = 0; i < d->n_sets; i++)
        sw->sets[k++] = d->sets[i];
    if (sw->extra_summary)
        sw->sets[k++] = "outputs.summary.file=\"summary.csv\"";
    int p = r >= 0 ? sw->run[r].point : -1 - r;
    for (int a = 0; a < d->n_axes; a++) {
        snprintf(axis_sets[a], 600, "%s=%s", d->axes[a].key, value_of(sw, p, a));
        sw->sets[k++] = axis_sets[a];
    }
    if (r >= 0 && seed_set != NULL) {
        snprintf(seed_set, n, "%s=%llu", sw->seed_key, (unsigned long long)sw->run[r].seed);
        sw->sets[k++] = seed_set;
    }
    return k;
}

/* Node-steps of a scene's protocol (its cost, as far as the order of the
 * runs needs it). */
static double cost_of(const anet_scene *s)
{
    double *forces = NULL, steps = 0.0;
    int *stage_of = NULL, n = 0;
    if (anet_scene_forces(s, &forces, &stage_of, &n) == ANET_OK)
        for (int k = 0; k < n; k++)
            steps += fmax(1.0, round(s->stages[stage_of[k]].time / s->dynamics.dt));
    free(forces);
    free(stage_of);
    return steps * s->network.rows * s->network.cols;
}

/* An output that names an absolute path: every run would write it. */
static const char *absolute_output(const anet_scene *s)
{
    const anet_scene_outputs *o = &s->outputs;
    if (o->observables.enabled && o->observables.file[0] == '/')
        return "outputs.observables.file";
    if (o->summary.enabled && o->summary.file[0] == '/')
        return "outputs.summary.file";
    if (o->state.enabled && o->state.file[0] == '/')
        return "outputs.state.file";
    if (o->movie.enabled && o->movie.file[0] == '/')
        return "outputs.movie.file";
    for (int i = 0; i < s->n_snapshots; i++)
        if (s->snapshots[i].file[0] == '/')
            return "outputs.snapshot.[i].file";
    for (int i = 0; i < s->n_heatmaps; i++)
        if (s->heatmaps[i].file[0] == '/')
            return "outputs.heatmap.[i].file";
    return NULL;
}

/* Checks every point's scene, and makes the runs (seeds, costs, names). */
static int plan(sweep *sw, anet_error *err)
{
    const anet_sweep_desc *d = sw->d;
    char axis_sets[ANET_SWEEP_MAX_AXES][600];
    for (int p = 0; p < sw->points; p++) {
        int k = sets_of(sw, -1 - p, axis_sets, NULL, 0);
        anet_scene *s = anet_scene_load(d->scene_path, sw->sets, k, err);
        if (s == NULL) {
            char text[sizeof err->text], where[400] = "";
            snprintf(text, sizeof text, "%s", err->text);
            for (int a = 0, at = 0; a < d->n_axes && at < (int)sizeof where; a++)
                at += snprintf(where + at, sizeof where - (size_t)at, "%s%s", a > 0 ? ", " : "",
                               axis_sets[a]);
            anet_error_reset(err);
            return anet_error_set(err, ANET_EINPUT, "sweep point %d (%s): %s", p, where, text);
        }
        const char *abs = absolute_output(s);
        uint64_t seed = 0;
        anet_scene_seed(s, sw->seed_key, &seed);
        double cost = cost_of(s);
        if (p == 0) {
            snprintf(sw->summary, sizeof sw->summary, "%s", s->outputs.summary.file);
            snprintf(sw->state, sizeof sw->state, "%s",
                     s->outputs.state.enabled ? s->outputs.state.file : "");
        }
        anet_scene_free(s);
        if (abs != NULL)
            return anet_error_set(err, ANET_EINPUT,
                                  "sweep point %d: %s is an absolute path: every run of a sweep "
                                  "writes into its own folder, so its outputs must be relative",
                                  p, abs);
        for (int smp = 0; smp < d->samples; smp++) {
            run_info *r = &sw->run[p * d->samples + smp];
            r->point = p;
            r->sample = smp;
            r->cost = cost;
            r->seed = seed + (uint64_t)smp;
            snprintf(r->name, sizeof r->name, "p%04d-s%03d", p, smp);
        }
    }
    return ANET_OK;
}

/* ---- the folder: manifest, records --------------------------------------- */

/* The sweep's identity: what makes its runs what they are. */
static int manifest_text(const sweep *sw, char **text, anet_error *err)
{
    const anet_sweep_desc *d = sw->d;
    size_t n = 0;
    FILE *f = open_memstream(text, &n);
    if (f == NULL)
        return anet_error_set(err, ANET_ENOMEM, "out of memory");
    fprintf(f,
            "# anet sweep: the sweep of this folder (anet sweep refuses another here)\n"
            "samples = %d\nseed_key = %s\nzip = %d\nshape_from = %s\n",
            d->samples, sw->seed_key, d->zip, d->shape_from != NULL ? d->shape_from : "-");
    for (int a = 0; a < d->n_axes; a++) {
        fprintf(f, "vary = %s:", d->axes[a].key);
        for (int i = 0; i < d->axes[a].n; i++)
            fprintf(f, " %s%s", d->axes[a].values[i], i + 1 < d->axes[a].n ? " |" : "");
        fprintf(f, "\n");
    }
    fprintf(f, "# the scene with the user's --set, resolved:\n");
    anet_scene *base = anet_scene_load(d->scene_path, d->sets, d->n_sets, err);
    int rc = base != NULL ? anet_scene_write(base, f) : err->status;
    anet_scene_free(base);
    if (fclose(f) != 0 && rc == ANET_OK)
        rc = anet_error_set(err, ANET_ENOMEM, "out of memory");
    return rc;
}

static int write_all(const char *path, const char *text, anet_error *err)
{
    anet_atomic a;
    int rc = anet_atomic_open(&a, path, err);
    if (rc != ANET_OK)
        return rc;
    fputs(text, a.f);
    return anet_atomic_commit(&a, err);
}

static int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* The folder is this sweep's: a new or empty one (the manifest written),
 * or one whose manifest is this sweep's. */
static int claim(const sweep *sw, anet_error *err)
{
    const char *dir = sw->d->outdir;
    char path[PATH], *want = NULL, *have = NULL;
    int rc = anet_mkdirs(dir, err);
    if (rc == ANET_OK)
        rc = manifest_text(sw, &want, err);
    snprintf(path, sizeof path, "%s/sweep.manifest", dir);
    if (rc == ANET_OK)
        rc = anet_read_file(path, &have, err);
    if (rc == ANET_OK && have == NULL) {
        DIR *dp = opendir(dir);
        int other = 0;
        for (struct dirent *e; dp != NULL && (e = readdir(dp)) != NULL;)
            other |= strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
        if (dp != NULL)
            closedir(dp);
        if (other)
            rc = anet_error_set(err, ANET_EINPUT,
                                "%s: not empty and not a sweep's folder (no sweep.manifest): "
                                "give a new or empty folder",
                                dir);
        else
            rc = write_all(path, want, err);
    } else if (rc == ANET_OK && strcmp(have, want) != 0) {
        rc = anet_error_set(err, ANET_EINPUT,
                            "%s holds another sweep (its sweep.manifest differs: the scene, the "
                            "varied keys and values, the samples or the seed key changed); give "
                            "a new folder, or the same scene and options to resume it",
                            dir);
    }
    free(want);
    free(have);
    return rc;
}

/* Removes path and everything below it (a run's folder, to start again). */
static void remove_tree(const char *path)
{
    DIR *dp = opendir(path);
    if (dp == NULL) {
        remove(path);
        return;
    }
    for (struct dirent *e; (e = readdir(dp)) != NULL;) {
        if (strcmp(e->d_name, ".") == 0 || strcmp(e->d_name, "..") == 0)
            continue;
        char sub[PATH];
        snprintf(sub, sizeof sub, "%s/%s", path, e->d_name);
        remove_tree(sub);
    }
    closedir(dp);
    rmdir(path);
}

/* ---- one run, in its own process ------------------------------------------ */

/* s in single quotes for a shell, into out (capacity n) at *k. */
static void quoted(char *out, size_t n, size_t *k, const char *s)
{
    *k += (size_t)snprintf(out + *k, *k < n ? n - *k : 0, " '");
    for (; *s != '\0' && *k + 5 < n; s++)
        if (*s == '\'')
            *k += (size_t)snprintf(out + *k, n - *k, "'\\''");
        else
            out[(*k)++] = *s;
    *k += (size_t)snprintf(out + *k, *k < n ? n - *k : 0, "'");
}

/* A run's progress callback: stop when the sweep's stop() says so. */
static int run_progress(void *ctx, const anet_sim *sim, int64_t step, int64_t total)
{
    (void)sim;
    (void)step;
    (void)total;
    const anet_sweep_desc *d = ctx;
    return d->stop != NULL && d->stop();
}

/* The child: runs r into dir (its outputs, its log), then _exits with the
 * run's exit code. Never returns. */
/* A run's share of this machine's cores (dynamics.threads = "auto"): the
 * cores over the runs going at once here, the sweep's jobs and, under
 * mpirun, the other ranks on this machine (OpenMPI's
 * OMPI_COMM_WORLD_LOCAL_SIZE), each running one. At least 1. */
static int core_share(const sweep *sw)
{
    long at_once = sw->d->jobs > 0 ? sw->d->jobs : 1;
    const char *local = getenv("OMPI_COMM_WORLD_LOCAL_SIZE");
    long ranks = local != NULL ? strtol(local, NULL, 10) : 1;
    if (ranks > 1)
        at_once += ranks - 1;
    long share = anet_cpus_available() / at_once;
    return share > 1 ? (int)share : 1;
}

static void child(sweep *sw, int r, const char *dir, pid_t parent)
{
    prctl(PR_SET_PDEATHSIG, SIGKILL); /* dies with the sweep */
    if (getppid() != parent)
        _exit(127);
    char log[PATH + 16];
    snprintf(log, sizeof log, "%s/log", dir);
    int fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0)
        _exit(4);
    dup2(fd, 1);
    dup2(fd, 2);
    close(fd);
    char axis_sets[ANET_SWEEP_MAX_AXES][600], seed[200], cmd[8192];
    int n = sets_of(sw, r, axis_sets, seed, sizeof seed);
    size_t k = (size_t)snprintf(cmd, sizeof cmd, "anet run");
    if (sw->d->scene_path != NULL)
        quoted(cmd, sizeof cmd, &k, sw->d->scene_path);
    for (int i = 0; i < n; i++) {
        k += (size_t)snprintf(cmd + k, k < sizeof cmd ? sizeof cmd - k : 0, " --set");
        quoted(cmd, sizeof cmd, &k, sw->sets[i]);
    }
    k += (size_t)snprintf(cmd + k, k < sizeof cmd ? sizeof cmd - k : 0, " -o");
    quoted(cmd, sizeof cmd, &k, dir);
    dprintf(2, "# %s\n", cmd);
    if (sw->d->run_setup != NULL)
        sw->d->run_setup();
    anet_sim_set_core_share(core_share(sw));
    anet_error err;
    anet_error_reset(&err);
    anet_sim *sim = NULL;
    anet_scene *scene = anet_scene_load(sw->d->scene_path, sw->sets, n, &err);
    anet_scene_note_overrides(scene, sw->sets, n);
    if (scene != NULL)
        sim = anet_sim_alloc(scene, &err);
    int rc = sim != NULL ? ANET_OK : err.status;
    if (rc == ANET_OK) {
        /* a run an earlier sweep stopped goes on from its checkpoint */
        const int resume = anet_run_can_resume(dir);
        int64_t at = -1;
        anet_run_desc desc = {dir,    cmd,     run_progress, (void *)sw->d, NULL,
                              resume, !resume, &at,          NULL};
        rc = anet_run_scene(scene, sim, &desc, &err);
        if (at >= 0)
            dprintf(2, "# resumed from its checkpoint at t = %g (step %lld)\n", at * sim->dt,
                    (long long)at);
    }
    if (rc != ANET_OK)
        dprintf(2, "anet: %s\n", err.text[0] ? err.text : anet_status_message(rc));
    anet_sim_free(sim); /* not needed before _exit, but keeps leak checkers quiet */
    anet_scene_free(scene);
    _exit(anet_status_exit_code(rc));
}

/* The last line of the run's log: its error. */
static void last_line(const char *dir, char *why, size_t n)
{
    char path[PATH + 16], *text = NULL;
    anet_error scratch;
    snprintf(path, sizeof path, "%s/log", dir);
    snprintf(why, n, "no log");
    if (anet_read_file(path, &text, &scratch) != ANET_OK || text == NULL)
        return;
    size_t len = strlen(text);
    while (len > 0 && text[len - 1] == '\n')
        text[--len] = '\0';
    const char *nl = strrchr(text, '\n');
    snprintf(why, n, "%s", nl != NULL ? nl + 1 : text);
    free(text);
}

/* ---- the workers ------------------------------------------------------------ */

/* A slot runs one run at a time: a local child process (pid), or an MPI
 * rank (rank > 0) that forks its own. */
typedef struct {
    pid_t pid;
    int rank;
    int run; /* the run it is on; -1: idle */
    double t0;
} worker;

/* A run to do and its cost: the costliest first, then in index order. */
typedef struct {
    double cost;
    int run;
} pending;

static int costliest_first(const void *a, const void *b)
{
    const pending *x = a, *y = b;
    if (x->cost != y->cost)
        return x->cost < y->cost ? 1 : -1;
    return (x->run > y->run) - (x->run < y->run);
}

/* A finished run's record: done, or failed with the reason. */
static int record(sweep *sw, int r, int status, const char *dir, char *why, size_t n,
                  anet_error *err)
{
    char path[PATH + 16];
    int ok = WIFEXITED(status) && WEXITSTATUS(status) == 0;
    if (WIFEXITED(status) && WEXITSTATUS(status) == anet_status_exit_code(ANET_EINTR)) {
        snprintf(why, n, "stopped, its checkpoint kept"); /* no record: it goes on next time */
        return ANET_OK;
    }
    if (ok) {
        snprintf(path, sizeof path, "%s/done", dir);
        sw->run[r].done = 1;
        return write_all(path, "done\n", err);
    }
    if (WIFSIGNALED(status))
        snprintf(why, n, "stopped by signal %d", WTERMSIG(status));
    else
        last_line(dir, why, n);
    snprintf(path, sizeof path, "%s/failed", dir);
    char text[700];
    snprintf(text, sizeof text, "%s\n", why);
    return write_all(path, text, err);
}

static void run_dir(const sweep *sw, int r, char *dir, size_t n)
{
    snprintf(dir, n, "%s/runs/%s", sw->d->outdir, sw->run[r].name);
}

/* Runs r in a child process; its pid, or -1 with err set. */
static pid_t fork_run(sweep *sw, int r, anet_error *err)
{
    char dir[PATH];
    run_dir(sw, r, dir, sizeof dir);
    fflush(NULL);
    pid_t parent = getpid(), pid = fork();
    if (pid < 0)
        anet_error_set(err, ANET_EIO, "cannot start a run: %s", strerror(errno));
    if (pid == 0)
        child(sw, r, dir, parent);
    return pid;
}

#ifdef ANET_HAVE_MPI
#include <mpi.h>
enum { TAG_RUN = 1, TAG_DONE = 2 };

/* An MPI rank other than 0: runs what rank 0 sends (a run index; -1:
 * stop), each in a child process, and sends back {run, wait status}. */
static void remote_worker(sweep *sw)
{
    for (;;) {
        int r = -1;
        MPI_Recv(&r, 1, MPI_INT, 0, TAG_RUN, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
        if (r < 0)
            return;
        anet_error scratch;
        int msg[2] = {r, 127 << 8}, status = 0;
        pid_t pid = fork_run(sw, r, &scratch);
        while (pid > 0 && waitpid(pid, &status, 0) < 0 && errno == EINTR)
            ;
        if (pid > 0)
            msg[1] = status;
        MPI_Send(msg, 2, MPI_INT, 0, TAG_DONE, MPI_COMM_WORLD);
    }
}

/* A result from a rank, if one has come: its slot and wait status. */
static int remote_result(worker *w, int n, int *slot, int *status)
{
    int flag = 0;
    MPI_Status st;
    MPI_Iprobe(MPI_ANY_SOURCE, TAG_DONE, MPI_COMM_WORLD, &flag, &st);
    if (!flag)
        return 0;
    int msg[2];
    MPI_Recv(msg, 2, MPI_INT, st.MPI_SOURCE, TAG_DONE, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    for (*slot = 0; *slot < n && w[*slot].rank != st.MPI_SOURCE; ++*slot)
        ;
    *status = msg[1];
    return *slot < n;
}

static void remote_send(int rank, int r)
{
    MPI_Send(&r, 1, MPI_INT, rank, TAG_RUN, MPI_COMM_WORLD);
}
#else
static int remote_result(worker *w, int n, int *slot, int *status)
{
    (void)w;
    (void)n;
    (void)slot;
    (void)status;
    return 0;
}

static void remote_send(int rank, int r)
{
    (void)rank;
    (void)r;
}
#endif

/* Waits for a slot's run to end: its slot and wait status and 1; 0 when
 * none is running any more or waiting failed (err set); -1 as soon as
 * stop() (if not NULL) says to stop. It polls (every 2 ms with ranks, 20
 * ms with stop: a run takes far longer) unless it can block in waitpid. */
static int wait_any(worker *w, int n, int remote, int (*stop)(void), int *slot, int *status,
                    anet_error *err)
{
    const int poll = remote || stop != NULL;
    for (;;) {
        if (stop != NULL && stop())
            return -1;
        int local = 0;
        for (int s = 0; s < n; s++)
            local += w[s].pid > 0;
        pid_t pid = local > 0 ? waitpid(-1, status, poll ? WNOHANG : 0) : 0;
        if (pid < 0 && errno != EINTR) {
            anet_error_set(err, ANET_EIO, "waiting for a run: %s", strerror(errno));
            return 0;
        }
        for (*slot = 0; pid > 0 && *slot < n; ++*slot)
            if (w[*slot].pid == pid)
                return 1;
        if (remote && remote_result(w, n, slot, status))
            return 1;
        if (!remote && local == 0)
            return 0;
        if (poll) {
            struct timespec ts = {0, remote ? 2000000 : 20000000};
            nanosleep(&ts, NULL);
        }
    }
}

/* Runs the runs not done on the slots (local child processes, then the
 * ranks), the costliest first; each run's end recorded as it comes. */
static int work(sweep *sw, int n_ranks, const anet_sweep_observer *obs, int *failed,
                anet_error *err)
{
    const int jobs = sw->d->jobs > 0 ? sw->d->jobs : 1, n = jobs + n_ranks - 1;
    pending *order = malloc((size_t)sw->runs * sizeof *order);
    worker *w = calloc((size_t)n, sizeof *w);
    if (order == NULL || w == NULL) {
        free(order);
        free(w);
        return anet_error_set(err, ANET_ENOMEM, "out of memory");
    }
    for (int s = 0; s < n; s++)
        w[s] = (worker){0, s < jobs ? 0 : s - jobs + 1, -1, 0.0};
    int n_pending = 0, done = 0, running = 0, rc = ANET_OK, stopping = 0;
    for (int r = 0; r < sw->runs; r++)
        if (!sw->run[r].done)
            order[n_pending++] = (pending){sw->run[r].cost, r};
    qsort(order, (size_t)n_pending, sizeof *order, costliest_first);
    for (int next = 0; rc == ANET_OK && (next < n_pending || running > 0);) {
        for (int s = 0; rc == ANET_OK && s < n && next < n_pending; s++) {
            if (w[s].run >= 0)
                continue;
            int r = order[next++].run;
            char dir[PATH];
            run_dir(sw, r, dir, sizeof dir);
            if (!anet_run_can_resume(dir)) /* else it goes on from its checkpoint */
                remove_tree(dir);
            if ((rc = anet_mkdirs(dir, err)) != ANET_OK)
                break;
            if (w[s].rank > 0)
                remote_send(w[s].rank, r);
            else if ((w[s].pid = fork_run(sw, r, err)) < 0)
                rc = err->status;
            if (rc != ANET_OK)
                break;
            w[s].run = r;
            w[s].t0 = anet_study_wall_now();
            running++;
            anet_sweep_item info = {
                r, sw->run[r].point, sw->run[r].sample, sw->run[r].name, 0, NULL, 0.0};
            if (obs->run_start != NULL)
                rc = obs->run_start(obs->ctx, &info, running, err);
        }
        int s, status = 0, got = 0;
        if (rc == ANET_OK && running > 0)
            got = wait_any(w, n, n_ranks > 1, stopping ? NULL : sw->d->stop, &s, &status, err);
        if (got < 0) {
            /* asked to stop: start no more; the local runs going are told
             * (once: each stops at its next progress update with its
             * checkpoint, and ends) and waited for */
            stopping = 1;
            next = n_pending;
            for (int k = 0; k < n; k++)
                if (w[k].pid > 0)
                    kill(w[k].pid, SIGTERM);
            continue;
        }
        if (rc != ANET_OK || running == 0 || got == 0) {
            rc = rc != ANET_OK || running == 0 ? rc : err->status;
            break;
        }
        const int r = w[s].run;
        w[s].run = -1;
        w[s].pid = 0;
        running--;
        char dir[PATH], why[600] = "";
        run_dir(sw, r, dir, sizeof dir);
        if ((rc = record(sw, r, status, dir, why, sizeof why, err)) != ANET_OK)
            break;
        const int stopped =
            WIFEXITED(status) && WEXITSTATUS(status) == anet_status_exit_code(ANET_EINTR);
        if (stopped) /* it goes on next time, from its checkpoint */
            continue;
        sw->run[r].done ? done++ : (*failed)++;
        anet_sweep_item info = {r,
                                sw->run[r].point,
                                sw->run[r].sample,
                                sw->run[r].name,
                                sw->run[r].done,
                                why,
                                anet_study_wall_now() - w[s].t0};
        if (obs->run_end != NULL)
            rc = obs->run_end(obs->ctx, &info, done, *failed, running, err);
    }
    if (rc == ANET_OK && stopping)
        rc = anet_error_set(err, ANET_EINTR,
                            "sweep stopped: %d run%s ended, the runs going stopped with their "
                            "checkpoints; run the same sweep again to go on",
                            done + *failed, done + *failed == 1 ? "" : "s");
    /* the end, or a failure of the sweep itself: local runs still going are
     * stopped; ranks finish theirs (their results are not recorded) */
    int busy = 0;
    for (int s = 0; s < n; s++) {
        if (w[s].pid > 0) {
            kill(w[s].pid, SIGKILL);
            waitpid(w[s].pid, NULL, 0);
        }
        busy += w[s].rank > 0 && w[s].run >= 0;
    }
    for (int slot, status; busy > 0;)
        if (remote_result(w, n, &slot, &status)) {
            w[slot].run = -1;
            busy--;
        }
    for (int s = 0; s < n; s++)
        if (w[s].rank > 0)
            remote_send(w[s].rank, -1);
    free(order);
    free(w);
    return rc;
}

/* ---- the combined tables ------------------------------------------------------ */

/* Mean, standard deviation and the 95 % half-width of x[0..n-1]
 * (Student's t with n - 1 degrees of freedom); NAN where undefined. */
static void moments(const double *x, int n, double *mean, double *sd, double *half)
{
    int same = n > 0;
    for (int i = 1; i < n && same; i++)
        same = x[i] == x[0];
    if (same) { /* exactly: a constant column (the force, the times) */
        *mean = x[0];
        *sd = *half = n > 1 ? 0.0 : NAN;
        return;
    }
    double s = 0.0, ss = 0.0;
    for (int i = 0; i < n; i++)
        s += x[i];
    *mean = n > 0 ? s / n : NAN;
    for (int i = 0; i < n; i++)
        ss += (x[i] - *mean) * (x[i] - *mean);
    *sd = n > 1 ? sqrt(ss / (n - 1)) : NAN;
    *half = n > 1 ? gsl_cdf_tdist_Pinv(0.975, n - 1) * *sd / sqrt((double)n) : NAN;
}

static void number(FILE *f, double x)
{
    if (isfinite(x))
        fprintf(f, ",%.12g", x);
    else
        fputc(',', f);
}

/* The ensemble rows of point p from its samples' summaries t[0..n-1];
 * the last one with O's mean, sd and half-width when there are shapes. */
static void ensemble_rows(FILE *f, const sweep *sw, int p, const anet_table *t, int n)
{
    const int rg_col = anet_table_column(t[0].header, "rg_mean");
    double *x = malloc((size_t)(n > 0 ? n : 1) * sizeof *x);
    for (int j = 0; x != NULL && n > 0 && j < t[0].n_rows; j++) {
        fprintf(f, "%d", p);
        for (int a = 0; a < sw->d->n_axes; a++) {
            fputc(',', f);
            anet_csv_field(f, value_of(sw, p, a));
        }
        int m = 0; /* the samples with this row */
        for (int i = 0; i < n; i++)
            m += j < t[i].n_rows;
        fprintf(f, ",%.12g,%d", t[0].num[(size_t)j * t[0].n_cols], m);
        for (int c = 1; c < t[0].n_cols; c++) {
            int k = 0;
            for (int i = 0; i < n; i++)
                if (j < t[i].n_rows && c < t[i].n_cols)
                    x[k++] = t[i].num[(size_t)j * t[i].n_cols + c];
            double mean, sd, half;
            moments(x, k, &mean, &sd, &half);
            number(f, mean);
            number(f, sd);
            number(f, half);
            if (c == rg_col && j + 1 == t[0].n_rows && sw->rg != NULL) {
                sw->rg[p] = mean;
                sw->rg_ci[p] = half;
            }
        }
        if (sw->state[0] != '\0') {
            int k = 0;
            for (int smp = 0; j + 1 == t[0].n_rows && smp < sw->d->samples; smp++) {
                const run_info *r = &sw->run[p * sw->d->samples + smp];
                if (r->done && isfinite(r->o))
                    x[k++] = r->o;
            }
            double mean = NAN, sd = NAN, half = NAN;
            if (k > 0)
                moments(x, k, &mean, &sd, &half);
            number(f, mean);
            number(f, sd);
            number(f, half);
        }
        fputc('\n', f);
    }
    free(x);
}

/* The header of ensemble.csv from the summary's: stage, samples, then
 * COLUMN_mean, COLUMN_sd, COLUMN_ci95 of every other column. */
static void ensemble_header(FILE *f, const sweep *sw, const char *header)
{
    fprintf(f, "point");
    for (int a = 0; a < sw->d->n_axes; a++)
        fprintf(f, ",%s", sw->d->axes[a].key);
    const char *c = strchr(header, ',');
    int first = (int)(c != NULL ? (size_t)(c - header) : strlen(header));
    fprintf(f, ",%.*s,samples", first, header);
    while (c != NULL) {
        const char *b = c + 1;
        c = strchr(b, ',');
        int len = (int)(c != NULL ? (size_t)(c - b) : strlen(b));
        fprintf(f, ",%.*s_mean,%.*s_sd,%.*s_ci95", len, b, len, b, len, b);
    }
    if (sw->state[0] != '\0')
        fprintf(f, ",o_mean,o_sd,o_ci95");
    fputc('\n', f);
}

/* ---- the ensemble shape -------------------------------------------------------- */

/* One shape: n nodes' positions and lattice places. */
typedef struct {
    int n;
    double *x, *y;
    int *i, *j;
} shape;

static void shape_free(shape *sh)
{
    free(sh->x);
    free(sh->y);
    free(sh->i);
    free(sh->j);
    memset(sh, 0, sizeof *sh);
}

/* The last state a run wrote (the rows of the largest t in its state
 * file) into sh. */
static int last_state(const char *path, shape *sh, anet_error *err)
{
    anet_table t;
    memset(sh, 0, sizeof *sh);
    int rc = anet_table_read(path, &t, err);
    if (rc != ANET_OK)
        return rc;
    const int ct = anet_table_column(t.header, "t"), cn = anet_table_column(t.header, "node"),
              ci = anet_table_column(t.header, "i"), cj = anet_table_column(t.header, "j"),
              cx = anet_table_column(t.header, "x"), cy = anet_table_column(t.header, "y");
    if (ct < 0 || cn < 0 || ci < 0 || cj < 0 || cx < 0 || cy < 0 || t.n_rows == 0) {
        anet_table_free(&t);
        return anet_error_set(err, ANET_EIO, "%s: not a state file with t, node, i, j, x, y", path);
    }
    double last = -INFINITY;
    for (int r = 0; r < t.n_rows; r++)
        last = fmax(last, t.num[(size_t)r * t.n_cols + ct]);
    for (int r = 0; r < t.n_rows; r++) {
        const double *v = t.num + (size_t)r * t.n_cols;
        if (v[ct] == last && v[cn] >= sh->n)
            sh->n = (int)v[cn] + 1;
    }
    sh->x = calloc((size_t)sh->n + 1, sizeof *sh->x);
    sh->y = calloc((size_t)sh->n + 1, sizeof *sh->y);
    sh->i = calloc((size_t)sh->n + 1, sizeof *sh->i);
    sh->j = calloc((size_t)sh->n + 1, sizeof *sh->j);
    if (!sh->x || !sh->y || !sh->i || !sh->j)
        rc = anet_error_set(err, ANET_ENOMEM, "out of memory");
    for (int r = 0; rc == ANET_OK && r < t.n_rows; r++) {
        const double *v = t.num + (size_t)r * t.n_cols;
        if (v[ct] != last)
            continue;
        int k = (int)v[cn];
        sh->x[k] = v[cx];
        sh->y[k] = v[cy];
        sh->i[k] = (int)v[ci];
        sh->j[k] = (int)v[cj];
    }
    anet_table_free(&t);
    if (rc != ANET_OK)
        shape_free(sh);
    return rc;
}

static void state_path(const sweep *sw, int r, char *path, size_t n)
{
    snprintf(path, n, "%s/runs/%s/%s", sw->d->outdir, sw->run[r].name, sw->state);
}

/* The point whose mean shape point p's samples are measured against: p,
 * or with shape_from the point with the same values but that axis's. */
static int reference_point(const sweep *sw, int p)
{
    if (sw->shape_axis < 0)
        return p;
    if (sw->d->zip)
        return sw->shape_value;
    int stride = 1;
    for (int b = sw->d->n_axes - 1; b > sw->shape_axis; b--)
        stride *= sw->d->axes[b].n;
    int here = (p / stride) % sw->d->axes[sw->shape_axis].n;
    return p + (sw->shape_value - here) * stride;
}

/* The picture of point p's mean shape (its links grey) with one of its
 * samples over it (passive links blue, active red): DIR/shapes/pPPPP.png. */
static int shape_picture(sweep *sw, int p, const shape *mean, const shape *one, const char *path,
                         anet_renderer **r, anet_error *err)
{
    char axis_sets[ANET_SWEEP_MAX_AXES][600];
    int k = sets_of(sw, -1 - p, axis_sets, NULL, 0);
    anet_scene *scene = anet_scene_load(sw->d->scene_path, sw->sets, k, err);
    anet_sim *sim = scene != NULL ? anet_sim_alloc(scene, err) : NULL;
    const int n = mean->n, size = 720;
    const anet_lattice *lat = sim != NULL ? sim->lat : NULL;
    double *x = NULL, *y = NULL;
    int *a = NULL, *b = NULL, n_links = 0, rc = sim != NULL ? ANET_OK : err->status;
    unsigned char *cat = NULL, *rgba = NULL;
    if (rc != ANET_OK)
        goto done;
    if (lat->n_nodes != n) {
        rc = anet_error_set(err, ANET_EIO, "%s: %d nodes in the state, %d in the sheet", path, n,
                            lat->n_nodes);
        goto done;
    }
    x = malloc(2 * (size_t)n * sizeof *x);
    y = malloc(2 * (size_t)n * sizeof *y);
    a = malloc(2 * (size_t)lat->n_slots * sizeof *a);
    b = malloc(2 * (size_t)lat->n_slots * sizeof *b);
    cat = malloc(2 * (size_t)lat->n_slots);
    rgba = malloc((size_t)size * size * 4);
    if (!x || !y || !a || !b || !cat || !rgba) {
        rc = anet_error_set(err, ANET_ENOMEM, "out of memory");
        goto done;
    }
    for (int i = 0; i < n; i++) {
        x[i] = mean->x[i];
        y[i] = mean->y[i];
        x[n + i] = one->x[i];
        y[n + i] = one->y[i];
    }
    for (int layer = 0; layer < 2; layer++)
        for (int sl = 0; sl < lat->n_slots; sl++) {
            if (!lat->slot_kept[sl])
                continue;
            a[n_links] = lat->slot_a[sl] + layer * n;
            b[n_links] = lat->slot_b[sl] + layer * n;
            cat[n_links++] = layer == 0             ? ANET_LINK_ACTIVE_OFF
                             : sim->slot_active[sl] ? ANET_LINK_ACTIVE_ON
                                                    : ANET_LINK_PASSIVE;
        }
    anet_render_desc desc = {.width = size, .height = size, .link_width = 1.5f};
    static const anet_scene_picture defaults; /* the scene's colours */
    anet_images_colors(&defaults, &desc);
    for (int c = 0; c < 3; c++)
        desc.active_off[c] = 0.72f; /* the mean shape: grey */
    anet_draw_list dl = {
        .n_nodes = 2 * n, .x = x, .y = y, .n_links = n_links, .a = a, .b = b, .category = cat};
    /* one renderer (one GL context) for every point's picture */
    if (*r == NULL && (*r = anet_renderer_alloc(&desc, err)) == NULL) {
        rc = err->status;
        goto done;
    }
    static const double fit[4] = {0.0, 0.0, 0.0, 0.0}; /* this picture's nodes */
    if ((rc = anet_renderer_set_view(*r, fit, err)) == ANET_OK &&
        (rc = anet_renderer_draw(*r, &dl, rgba, err)) == ANET_OK)
        rc = anet_png_write(path, rgba, size, size, size * 4, 4, NULL, 0, err);
done:
    free(x);
    free(y);
    free(a);
    free(b);
    free(cat);
    free(rgba);
    anet_sim_free(sim);
    anet_scene_free(scene);
    return rc;
}

typedef struct {
    sweep *sw;
    const shape *mean;
    const int *count;
    const char *dir;
} shape_pictures_ctx;

/* The picture of every point with samples: its mean shape and its first
 * done sample, one renderer for all. */
static int shape_pictures(void *vctx, anet_error *err)
{
    const shape_pictures_ctx *c = vctx;
    sweep *sw = c->sw;
    anet_renderer *renderer = NULL;
    char path[PATH + ANET_PATH_MAX];
    int rc = ANET_OK;
    for (int p = 0; rc == ANET_OK && p < sw->points; p++) {
        if (c->count[p] == 0)
            continue;
        int first = p * sw->d->samples;
        while (!sw->run[first].done)
            first++;
        shape one;
        state_path(sw, first, path, sizeof path);
        if ((rc = last_state(path, &one, err)) != ANET_OK)
            break;
        snprintf(path, sizeof path, "%s/p%04d.png", c->dir, p);
        rc = shape_picture(sw, p, &c->mean[p], &one, path, &renderer, err);
        shape_free(&one);
    }
    anet_renderer_free(renderer);
    return rc;
}

/* The mean shape of every point over its done samples (DIR/shapes/
 * pPPPP.csv), each done run's O from its reference's (DIR/shape.csv).
 * Nothing without a state output. */
static int shapes(sweep *sw, anet_error *err)
{
    const anet_sweep_desc *d = sw->d;
    for (int r = 0; r < sw->runs; r++)
        sw->run[r].o = NAN;
    if (sw->state[0] == '\0')
        return ANET_OK;
    shape *mean = calloc((size_t)sw->points, sizeof *mean);
    int *count = calloc((size_t)sw->points, sizeof *count);
    int rc =
        mean != NULL && count != NULL ? ANET_OK : anet_error_set(err, ANET_ENOMEM, "out of memory");
    char path[PATH + ANET_PATH_MAX], dir[PATH];
    snprintf(dir, sizeof dir, "%s/shapes", d->outdir);
    if (rc == ANET_OK)
        rc = anet_mkdirs(dir, err);
    for (int r = 0; rc == ANET_OK && r < sw->runs; r++) {
        const run_info *ri = &sw->run[r];
        if (!ri->done)
            continue;
        shape one;
        state_path(sw, r, path, sizeof path);
        if ((rc = last_state(path, &one, err)) != ANET_OK)
            break;
        shape *m = &mean[ri->point];
        if (count[ri->point]++ == 0) {
            *m = one;
            continue;
        }
        if (one.n != m->n)
            rc = anet_error_set(err, ANET_EIO, "%s: %d nodes, the point's first sample %d", path,
                                one.n, m->n);
        for (int k = 0; rc == ANET_OK && k < m->n; k++) {
            m->x[k] += one.x[k];
            m->y[k] += one.y[k];
        }
        shape_free(&one);
    }
    for (int p = 0; rc == ANET_OK && p < sw->points; p++) {
        if (count[p] == 0)
            continue;
        for (int k = 0; k < mean[p].n; k++) {
            mean[p].x[k] /= count[p];
            mean[p].y[k] /= count[p];
        }
        anet_atomic a;
        snprintf(path, sizeof path, "%s/p%04d.csv", dir, p);
        if ((rc = anet_atomic_open(&a, path, err)) != ANET_OK)
            break;
        fprintf(a.f, "node,i,j,x,y,samples\n");
        for (int k = 0; k < mean[p].n; k++)
            fprintf(a.f, "%d,%d,%d,%.12g,%.12g,%d\n", k, mean[p].i[k], mean[p].j[k], mean[p].x[k],
                    mean[p].y[k], count[p]);
        if ((rc = anet_atomic_commit(&a, err)) != ANET_OK)
            break;
    }
    /* the pictures, drawn in a child process: this one forks more runs */
    shape_pictures_ctx pc = {sw, mean, count, dir};
    if (rc == ANET_OK)
        rc = anet_study_in_child(shape_pictures, &pc, err);
    /* O of each done run from its reference's mean shape */
    anet_atomic a;
    memset(&a, 0, sizeof a);
    snprintf(path, sizeof path, "%s/shape.csv", d->outdir);
    if (rc == ANET_OK && (rc = anet_atomic_open(&a, path, err)) == ANET_OK) {
        fprintf(a.f, "point,sample");
        for (int ax = 0; ax < d->n_axes; ax++)
            fprintf(a.f, ",%s", d->axes[ax].key);
        fprintf(a.f, ",%s,reference_point,o\n", sw->seed_key);
    }
    for (int r = 0; rc == ANET_OK && r < sw->runs; r++) {
        run_info *ri = &sw->run[r];
        const int q = reference_point(sw, ri->point);
        if (!ri->done || count[q] == 0)
            continue;
        shape one;
        state_path(sw, r, path, sizeof path);
        if ((rc = last_state(path, &one, err)) != ANET_OK)
            break;
        if (one.n != mean[q].n) {
            rc = anet_error_set(err, ANET_EINPUT,
                                "the shape of %s has %d nodes, its reference point %d's %d: "
                                "--shape-from needs sheets of one size",
                                ri->name, one.n, q, mean[q].n);
        } else {
            double s2 = 0.0;
            for (int k = 0; k < one.n; k++) {
                double dx = one.x[k] - mean[q].x[k], dy = one.y[k] - mean[q].y[k];
                s2 += dx * dx + dy * dy;
            }
            ri->o = sqrt(s2 / one.n);
            fprintf(a.f, "%d,%d", ri->point, ri->sample);
            for (int ax = 0; ax < d->n_axes; ax++) {
                fputc(',', a.f);
                anet_csv_field(a.f, value_of(sw, ri->point, ax));
            }
            fprintf(a.f, ",%llu,%d,%.12g\n", (unsigned long long)ri->seed, q, ri->o);
        }
        shape_free(&one);
    }
    if (rc == ANET_OK)
        rc = anet_atomic_commit(&a, err);
    anet_atomic_abort(&a);
    for (int p = 0; mean != NULL && p < sw->points; p++)
        shape_free(&mean[p]);
    free(mean);
    free(count);
    return rc;
}

/* sweep.csv and ensemble.csv from the done runs, in their order. */
static int combine(const sweep *sw, anet_error *err)
{
    const anet_sweep_desc *d = sw->d;
    char path[PATH], epath[PATH];
    snprintf(path, sizeof path, "%s/sweep.csv", d->outdir);
    snprintf(epath, sizeof epath, "%s/ensemble.csv", d->outdir);
    anet_table *t = calloc((size_t)d->samples, sizeof *t);
    anet_atomic a, e;
    memset(&a, 0, sizeof a);
    memset(&e, 0, sizeof e);
    int rc = t == NULL ? anet_error_set(err, ANET_ENOMEM, "out of memory") : ANET_OK;
    if (rc == ANET_OK && (rc = anet_atomic_open(&a, path, err)) == ANET_OK)
        rc = anet_atomic_open(&e, epath, err);
    char *header = NULL;
    for (int p = 0; rc == ANET_OK && p < sw->points; p++) {
        int n = 0;
        for (int s = 0; rc == ANET_OK && s < d->samples; s++) {
            const run_info *r = &sw->run[p * d->samples + s];
            if (!r->done)
                continue;
            char sp[PATH];
            snprintf(sp, sizeof sp, "%s/runs/%s/%s", d->outdir, r->name, sw->summary);
            if ((rc = anet_table_read(sp, &t[n], err)) != ANET_OK)
                break;
            if (header == NULL) {
                header = strdup(t[n].header);
                fprintf(a.f, "point,sample");
                for (int ax = 0; ax < d->n_axes; ax++)
                    fprintf(a.f, ",%s", d->axes[ax].key);
                fprintf(a.f, ",%s,%s\n", sw->seed_key, t[n].header);
                ensemble_header(e.f, sw, t[n].header);
            } else if (strcmp(header, t[n].header) != 0) {
                rc = anet_error_set(err, ANET_EIO, "%s: its columns differ from the first run's",
                                    sp);
                break;
            }
            for (int j = 0; j < t[n].n_rows; j++) {
                fprintf(a.f, "%d,%d", p, s);
                for (int ax = 0; ax < d->n_axes; ax++) {
                    fputc(',', a.f);
                    anet_csv_field(a.f, value_of(sw, p, ax));
                }
                fprintf(a.f, ",%llu,%s\n", (unsigned long long)r->seed, t[n].row[j]);
            }
            n++;
        }
        if (rc == ANET_OK)
            ensemble_rows(e.f, sw, p, t, n);
        for (int i = 0; i < n; i++)
            anet_table_free(&t[i]);
    }
    free(header);
    free(t);
    if (rc == ANET_OK && (ferror(a.f) || ferror(e.f)))
        rc = anet_error_set(err, ANET_EIO, "%s: cannot write", path);
    if (rc == ANET_OK && (rc = anet_atomic_commit(&a, err)) == ANET_OK)
        rc = anet_atomic_commit(&e, err);
    anet_atomic_abort(&a);
    anet_atomic_abort(&e);
    return rc;
}

/* ---- the charts ---------------------------------------------------------------- */

/* Whether every value of axis a is a number (then the x axis is numeric). */
static int numeric_axis(const anet_sweep_axis *ax)
{
    for (int i = 0; i < ax->n; i++) {
        char *end = NULL;
        strtod(ax->values[i], &end);
        if (end == ax->values[i] || *end != '\0')
            return 0;
    }
    return 1;
}

/* The index of point p's value on axis a. */
static int index_of(const sweep *sw, int p, int a)
{
    if (sw->d->zip)
        return p;
    int stride = 1;
    for (int b = sw->d->n_axes - 1; b > a; b--)
        stride *= sw->d->axes[b].n;
    return (p / stride) % sw->d->axes[a].n;
}

typedef struct {
    const sweep *sw;
    const char *title;
    int axis;
} sweep_charts;

static int point_at(const sweep *sw, int first, int a, int i);

/* The curves of the chart of axis a that have a value: the first point of
 * each (its value on a the first), at most 24. */
static int curves_of(const sweep *sw, int a, int *first)
{
    int n = 0;
    for (int p = 0; p < sw->points && n < 24; p++) {
        if (index_of(sw, p, a) != 0 || (sw->d->zip && p > 0))
            continue;
        int any = 0;
        for (int i = 0; i < sw->d->axes[a].n && !any; i++)
            any = isfinite(sw->rg[point_at(sw, p, a, i)]);
        if (any)
            first[n++] = p;
    }
    return n;
}

/* The point of curve `first` at value i of axis a. */
static int point_at(const sweep *sw, int first, int a, int i)
{
    if (sw->d->zip)
        return i;
    int stride = 1;
    for (int b = sw->d->n_axes - 1; b > a; b--)
        stride *= sw->d->axes[b].n;
    return first + i * stride;
}

/* The chart of one axis: Rg's mean with its 95 % interval against its
 * values, a curve per combination of the other axes' values (one data
 * block of sweep_A.csv each). */
static void sweep_chart(FILE *f, int chart, const void *ctx)
{
    (void)chart;
    const sweep_charts *c = ctx;
    const sweep *sw = c->sw;
    const anet_sweep_desc *d = sw->d;
    const int a = c->axis;
    const anet_sweep_axis *ax = &d->axes[a];
    fprintf(f,
            "set title \"%s: Rg against %s\"\nset xlabel '%s'\n"
            "set ylabel 'Rg (b), mean over the samples, 95%% interval'\n"
            "set offsets graph 0.05, graph 0.05, graph 0.05, graph 0.05\n"
            "set datafile separator whitespace\n",
            c->title, ax->key, ax->key);
    if (!numeric_axis(ax)) {
        fprintf(f, "set xtics (");
        for (int i = 0; i < ax->n; i++)
            fprintf(f, "%s\"%s\" %d", i > 0 ? ", " : "", ax->values[i], i);
        fprintf(f, ")\n");
    }
    int first[24], n = curves_of(sw, a, first);
    fprintf(f, "plot ");
    for (int k = 0; k < n; k++) {
        char title[600] = "Rg";
        size_t kt = 0;
        for (int b = 0; b < d->n_axes && !d->zip; b++)
            if (b != a)
                kt += (size_t)snprintf(title + kt, kt < sizeof title ? sizeof title - kt : 0,
                                       "%s%s = %s", kt > 0 ? ", " : "", d->axes[b].key,
                                       value_of(sw, first[k], b));
        fprintf(f, "%s'sweep_%d.csv' index %d using 1:2:3 with yerrorlines lw 2 pt %d title \"%s\"",
                k > 0 ? ", \\\n     " : "", a, k, 5 + k, title);
    }
    fprintf(f, "\n");
}

/* A chart per varied key: DIR/sweep_A.csv (a block per curve: x, rg,
 * rg_ci95) and sweep_A.png, .svg with sweep_A.gp. */
static int charts(const sweep *sw, anet_error *err)
{
    const anet_sweep_desc *d = sw->d;
    char title[160];
    snprintf(title, sizeof title, "%d points x %d samples", sw->points, d->samples);
    int rc = ANET_OK;
    for (int a = 0; rc == ANET_OK && a < d->n_axes; a++) {
        char base[32], path[PATH + 40];
        snprintf(base, sizeof base, "sweep_%d", a);
        snprintf(path, sizeof path, "%s/%s.csv", d->outdir, base);
        anet_atomic at;
        if ((rc = anet_atomic_open(&at, path, err)) != ANET_OK)
            break;
        const int numeric = numeric_axis(&d->axes[a]);
        int first[24], n = curves_of(sw, a, first);
        if (n == 0) { /* no point has a value: no chart */
            anet_atomic_abort(&at);
            continue;
        }
        for (int k = 0; k < n; k++) {
            fprintf(at.f, "# %s rg rg_ci95 (curve %d)\n", d->axes[a].key, k);
            for (int i = 0; i < d->axes[a].n; i++) {
                int p = point_at(sw, first[k], a, i);
                if (!isfinite(sw->rg[p]))
                    continue;
                if (numeric)
                    fprintf(at.f, "%s %.12g %.12g\n", d->axes[a].values[i], sw->rg[p],
                            isfinite(sw->rg_ci[p]) ? sw->rg_ci[p] : 0.0);
                else
                    fprintf(at.f, "%d %.12g %.12g\n", i, sw->rg[p],
                            isfinite(sw->rg_ci[p]) ? sw->rg_ci[p] : 0.0);
            }
            fprintf(at.f, "\n\n");
        }
        if ((rc = anet_atomic_commit(&at, err)) != ANET_OK)
            break;
        const char *names[1] = {base};
        sweep_charts ctx = {sw, title, a};
        rc = anet_study_charts(d->outdir, base, names, 1, sweep_chart, &ctx, err);
    }
    return rc;
}

/* ---- the sweep -------------------------------------------------------------- */

/* shape_from's axis and value index into sw. */
static int shape_from(sweep *sw, anet_error *err)
{
    const anet_sweep_desc *d = sw->d;
    sw->shape_axis = sw->shape_value = -1;
    if (d->shape_from == NULL)
        return ANET_OK;
    const char *k;
    size_t len;
    if (anet_scene_set_key(d->shape_from, &k, &len) != ANET_OK)
        return anet_error_set(err, ANET_EUSAGE, "--shape-from '%s': expected KEY=VALUE",
                              d->shape_from);
    const char *v = strchr(d->shape_from, '=') + 1;
    while (isspace((unsigned char)*v))
        v++;
    char *end = NULL;
    const double num = strtod(v, &end);
    const int numeric = end != v && *end == '\0';
    for (int a = 0; a < d->n_axes; a++) {
        if (strlen(d->axes[a].key) != len || strncmp(d->axes[a].key, k, len) != 0)
            continue;
        for (int i = 0; i < d->axes[a].n; i++) {
            const char *w = d->axes[a].values[i];
            if (strcmp(w, v) == 0 || (numeric && strtod(w, NULL) == num)) {
                sw->shape_axis = a;
                sw->shape_value = i;
                return ANET_OK;
            }
        }
        return anet_error_set(err, ANET_EUSAGE, "--shape-from '%s': %.*s has no value %s",
                              d->shape_from, (int)len, k, v);
    }
    return anet_error_set(err, ANET_EUSAGE, "--shape-from '%s': %.*s is not a varied key",
                          d->shape_from, (int)len, k);
}

/* The description's own checks, before anything is read or written. */
static int check_desc(const anet_sweep_desc *d, const char *seed_key, int *points, anet_error *err)
{
    if (d->n_axes > ANET_SWEEP_MAX_AXES)
        return anet_error_set(err, ANET_EUSAGE, "at most %d --vary keys", ANET_SWEEP_MAX_AXES);
    if (d->samples < 1)
        return anet_error_set(err, ANET_EUSAGE, "--samples %d: at least 1", d->samples);
    if (!anet_scene_key_is_seed(seed_key))
        return anet_error_set(err, ANET_EUSAGE,
                              "--seed-key %s: not a seed key (activity.seed, "
                              "activity.pattern_seed, network.seed or network.jitter_seed)",
                              seed_key);
    double n = d->n_axes > 0 ? (d->zip ? d->axes[0].n : 1) : 1;
    for (int a = 0; a < d->n_axes; a++) {
        for (int b = 0; b < a; b++)
            if (strcmp(d->axes[a].key, d->axes[b].key) == 0)
                return anet_error_set(err, ANET_EUSAGE, "--vary %s: given twice", d->axes[a].key);
        if (d->zip && d->axes[a].n != d->axes[0].n)
            return anet_error_set(err, ANET_EUSAGE,
                                  "--zip: --vary %s has %d values and --vary %s %d: zipped keys "
                                  "need as many values each",
                                  d->axes[a].key, d->axes[a].n, d->axes[0].key, d->axes[0].n);
        if (!d->zip)
            n *= d->axes[a].n;
    }
    if (n * d->samples > ANET_SWEEP_MAX_RUNS)
        return anet_error_set(err, ANET_EUSAGE, "%.0f runs: at most %d in one sweep",
                              n * d->samples, ANET_SWEEP_MAX_RUNS);
    *points = (int)n;
    return ANET_OK;
}

/* The number of MPI ranks this process was started with by mpirun (1:
 * none), from the launcher's environment. */
int anet_sweep_launched_ranks(void)
{
    static const char *const vars[] = {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_SIZE"};
    for (size_t i = 0; i < sizeof vars / sizeof *vars; i++) {
        const char *v = getenv(vars[i]);
        if (v != NULL && atoi(v) > 1)
            return atoi(v);
    }
    return 1;
}

int anet_sweep_launched_rank(void)
{
    static const char *const vars[] = {"OMPI_COMM_WORLD_RANK", "PMI_RANK", "PMIX_RANK"};
    for (size_t i = 0; i < sizeof vars / sizeof *vars; i++) {
        const char *v = getenv(vars[i]);
        if (v != NULL)
            return atoi(v);
    }
    return 0;
}

/* The sweep of d, its runs not yet planned (free sw->run and sw->sets). */
static int sweep_init(sweep *sw, const anet_sweep_desc *d, anet_error *err)
{
    *sw = (sweep){.d = d, .seed_key = d->seed_key != NULL ? d->seed_key : "activity.seed"};
    int rc = check_desc(d, sw->seed_key, &sw->points, err);
    if (rc == ANET_OK)
        rc = shape_from(sw, err);
    if (rc != ANET_OK)
        return rc;
    sw->runs = sw->points * d->samples;
    sw->run = calloc((size_t)sw->runs, sizeof *sw->run);
    sw->sets = malloc((size_t)(d->n_sets + d->n_axes + 2) * sizeof *sw->sets);
    if (sw->run == NULL || sw->sets == NULL)
        return anet_error_set(err, ANET_ENOMEM, "out of memory");
    return ANET_OK;
}

/* The plan of the sweep described, its runs' records read from the folder. */
static int plan_of(sweep *sw, anet_sweep_plan *pl, int n_ranks)
{
    const anet_sweep_desc *d = sw->d;
    *pl = (anet_sweep_plan){sw->points, d->samples, sw->runs, 0, 0, 0.0, n_ranks};
    for (int r = 0; r < sw->runs; r++) {
        char path[PATH + 16];
        snprintf(path, sizeof path, "%s/runs/%s/done", d->outdir, sw->run[r].name);
        sw->run[r].done = d->outdir != NULL && exists(path);
        pl->done_before += sw->run[r].done;
        if (!sw->run[r].done) {
            pl->steps += sw->run[r].cost;
            snprintf(path, sizeof path, "%s/runs/%s", d->outdir, sw->run[r].name);
            pl->to_resume += d->outdir != NULL && anet_run_can_resume(path);
        }
    }
    return ANET_OK;
}

/* The base scene's summary: whether the sweep adds one; then the plan. */
static int prepare(sweep *sw, anet_error *err)
{
    const anet_sweep_desc *d = sw->d;
    anet_scene *base = anet_scene_load(d->scene_path, d->sets, d->n_sets, err);
    if (base == NULL)
        return err->status;
    sw->extra_summary = !base->outputs.summary.enabled;
    anet_scene_free(base);
    return plan(sw, err);
}

/* Tells the other ranks whether the sweep goes ahead (rank 0), or hears it. */
static int go_ahead(int n_ranks, int go)
{
#ifdef ANET_HAVE_MPI
    if (n_ranks > 1)
        MPI_Bcast(&go, 1, MPI_INT, 0, MPI_COMM_WORLD);
#else
    (void)n_ranks;
#endif
    return go;
}

/* Rank 0's part, or the whole sweep without MPI: plans, claims the folder,
 * lets the other ranks start, runs, combines. */
static int lead(sweep *sw, int n_ranks, const anet_sweep_observer *obs, anet_error *err)
{
    const anet_sweep_desc *d = sw->d;
    int rc = prepare(sw, err);
    if (rc == ANET_OK)
        rc = claim(sw, err);
    if (!go_ahead(n_ranks, rc == ANET_OK))
        return rc;
    anet_sweep_plan pl;
    plan_of(sw, &pl, n_ranks);
    if (obs->begin != NULL && (rc = obs->begin(obs->ctx, &pl, err)) != ANET_OK) {
        for (int k = 1; k < n_ranks; k++) /* the ranks wait for their first run */
            remote_send(k, -1);
        return rc;
    }
    int failed = 0;
    sw->rg = malloc((size_t)sw->points * sizeof *sw->rg);
    sw->rg_ci = malloc((size_t)sw->points * sizeof *sw->rg_ci);
    if (sw->rg == NULL || sw->rg_ci == NULL)
        return anet_error_set(err, ANET_ENOMEM, "out of memory");
    for (int p = 0; p < sw->points; p++)
        sw->rg[p] = sw->rg_ci[p] = NAN;
    if ((rc = work(sw, n_ranks, obs, &failed, err)) != ANET_OK ||
        (rc = shapes(sw, err)) != ANET_OK || (rc = combine(sw, err)) != ANET_OK ||
        (rc = charts(sw, err)) != ANET_OK)
        return rc;
    if (failed > 0)
        rc = anet_error_set(err, ANET_ENUMERIC,
                            "%d of %d runs failed (each has its reason in %s/runs/NAME/failed "
                            "and its log); sweep.csv and ensemble.csv hold the others; run the "
                            "sweep again to retry them",
                            failed, sw->runs, d->outdir);
    return rc;
}

int anet_sweep_axes_of_scene(const anet_scene *scene, anet_sweep_axis *axes, int *n,
                             anet_error *err)
{
    *n = 0;
    if (!scene->sweep.enabled)
        return ANET_OK;
    for (int i = 0; i < scene->sweep.n_vary && i < ANET_SWEEP_MAX_AXES; i++) {
        const anet_scene_vary *v = &scene->sweep.vary[i];
        char spec[sizeof v->key + sizeof v->values + 2];
        snprintf(spec, sizeof spec, "%s=%s", v->key, v->values);
        anet_error e;
        anet_error_reset(&e);
        int rc = anet_sweep_axis_parse(spec, &axes[i], &e);
        if (rc != ANET_OK) {
            for (int k = 0; k < i; k++)
                anet_sweep_axis_free(&axes[k]);
            /* the parser's message names --vary: name the scene's item instead */
            const char *why = strstr(e.text, "': ");
            return anet_error_set(err, rc == ANET_EUSAGE ? ANET_EINPUT : rc,
                                  "%s:%d: sweep.vary.[%d]: %s=%s: %s", scene->source, v->line, i,
                                  v->key, v->values, why != NULL ? why + 3 : e.text);
        }
        *n = i + 1;
    }
    return ANET_OK;
}

int anet_sweep_estimate(const anet_sweep_desc *d, anet_sweep_plan *pl, anet_error *err)
{
    sweep sw;
    int rc = sweep_init(&sw, d, err);
    if (rc == ANET_OK && (rc = prepare(&sw, err)) == ANET_OK)
        plan_of(&sw, pl, 1);
    free(sw.run);
    free(sw.sets);
    return rc;
}

#ifdef ANET_HAVE_MPI
/* MPI ends with the process (atexit), after its last sweep. */
static void mpi_end(void)
{
    int done = 0;
    MPI_Finalized(&done);
    if (!done)
        MPI_Finalize();
}
#endif

int anet_sweep_run(const anet_sweep_desc *d, const anet_sweep_observer *obs, anet_error *err)
{
    sweep sw = {.d = d};
    int rank = 0, n_ranks = anet_sweep_launched_ranks();
    if (d->rank != NULL)
        *d->rank = 0;
#ifdef ANET_HAVE_MPI
    if (n_ranks > 1) {
        setenv("OMPI_MCA_mpi_warn_on_fork", "0", 0); /* each run is a child process */
        int inited = 0;
        MPI_Initialized(&inited);
        if (!inited) { /* once a process: a figure runs a sweep per part */
            MPI_Init(NULL, NULL);
            atexit(mpi_end);
        }
        MPI_Comm_rank(MPI_COMM_WORLD, &rank);
        MPI_Comm_size(MPI_COMM_WORLD, &n_ranks);
        if (d->rank != NULL)
            *d->rank = rank;
    }
#else
    if (n_ranks > 1)
        return anet_error_set(err, ANET_EUSAGE,
                              "started by mpirun with %d ranks, but this anet was built without "
                              "MPI (install libopenmpi-dev and build again; docs/sweeps.md)",
                              n_ranks);
#endif
    int rc = sweep_init(&sw, d, err);
    /* every rank finds the same description bad: none waits for another */
    if (rc == ANET_OK && rank == 0) {
        rc = lead(&sw, n_ranks, obs, err);
    } else if (rc == ANET_OK) {
#ifdef ANET_HAVE_MPI
        anet_error scratch;
        anet_error_reset(&scratch);
        if (go_ahead(n_ranks, 0) && prepare(&sw, &scratch) == ANET_OK)
            remote_worker(&sw);
#endif
        rc = ANET_OK; /* rank 0 reports */
    }
    free(sw.run);
    free(sw.sets);
    free(sw.rg);
    free(sw.rg_ci);
    return rank == 0 ? rc : ANET_OK;
}
