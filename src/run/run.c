#include "run/run.h"

#include "sim/hessian.h"
#include "sim/stepper.h"

#include <dirent.h>
#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/types.h>
#include <unistd.h>

#include "io/ckpt.h"
#include "io/csv.h"
#include "run/images.h"
#include "run/outputs.h"

static void out_path(char *buf, size_t cap, const char *dir, const char *file)
{
    if (file[0] == '/')
        snprintf(buf, cap, "%s", file);
    else
        snprintf(buf, cap, "%s/%s", dir, file);
}

double anet_block_sem(const double *v, int n)
{
    if (n < 2)
        return NAN;
    double *b = malloc((size_t)n * sizeof *b);
    if (b == NULL)
        return NAN;
    memcpy(b, v, (size_t)n * sizeof *b);
    double best = 0.0;
    for (int m = n, level = 0; m >= 2; level++) {
        if (level == 0 || m >= 16) {
            double mean = 0.0, var = 0.0;
            for (int i = 0; i < m; i++)
                mean += b[i];
            mean /= m;
            for (int i = 0; i < m; i++)
                var += (b[i] - mean) * (b[i] - mean);
            double sem = sqrt(var / ((double)m * (m - 1)));
            if (sem > best)
                best = sem;
        }
        int h = m / 2;
        for (int i = 0; i < h; i++)
            b[i] = 0.5 * (b[2 * i] + b[2 * i + 1]);
        m = h;
    }
    free(b);
    return best;
}

/* An output time (absolute; < 0: "end") must fall within the run. key names
 * it for the message ("outputs.state.at", "outputs.snapshot.[2].at"). */
static int check_time(const anet_scene *scene, const anet_sim *sim, const char *key, double t,
                      anet_error *err)
{
    if (t >= 0 && anet_sim_time_to_step(sim, t) > sim->total_steps)
        return anet_error_set(err, ANET_EINPUT,
                              "%s: %s: time %g is after the end of the run (t = %g)", scene->source,
                              key, t, sim->total_steps * sim->dt);
    return ANET_OK;
}

/* A dt beyond the method's predicted limit c / lambda_max (worst case at
 * the start) is refused unless dynamics.allow_unstable; rkc has no limit. */
int anet_run_check_stability(const anet_scene *scene, const anet_sim *sim, anet_error *err)
{
    const anet_stepper_type *t = anet_stepper_type_of(sim->stepper);
    if (t->stability <= 0.0 || scene->dynamics.allow_unstable)
        return ANET_OK;
    double lam = 0.0, fmax = 0.0;
    int rc = anet_sim_lambda_worst(sim, 1e-6, &lam, &fmax, err);
    if (rc != ANET_OK || !(lam > 0.0))
        return rc;
    double limit = t->stability / lam;
    if (sim->dt <= limit)
        return ANET_OK;
    return anet_error_set(err, ANET_EINPUT,
                          "%s: dynamics.dt = %g exceeds the stability limit of %s, %.4g / "
                          "lambda_max = %.6g (lambda_max = %.6g at the start, every active link "
                          "ON at f = %g): use dt <= %.6g, a method without the limit "
                          "(dynamics.method = \"rkc\"), or dynamics.allow_unstable = true to run "
                          "it anyway",
                          scene->source, sim->dt, t->name, t->stability, limit, lam, fmax, limit);
}

int anet_run_validate(const anet_scene *scene, const anet_sim *sim, anet_error *err)
{
    const anet_scene_state *st = &scene->outputs.state;
    const anet_scene_movie *mv = &scene->outputs.movie;
    char key[64];
    int rc = ANET_OK;
    for (int i = 0; rc == ANET_OK && st->enabled && i < st->n_at; i++)
        rc = check_time(scene, sim, "outputs.state.at", st->at[i], err);
    if (rc == ANET_OK && mv->enabled)
        rc = check_time(scene, sim, "outputs.movie.from", mv->from, err);
    for (int i = 0; rc == ANET_OK && i < scene->n_heatmaps; i++) {
        snprintf(key, sizeof key, "outputs.heatmap.[%d].at", i);
        rc = check_time(scene, sim, key, scene->heatmaps[i].at, err);
    }
    for (int i = 0; rc == ANET_OK && i < scene->n_snapshots; i++) {
        snprintf(key, sizeof key, "outputs.snapshot.[%d].at", i);
        rc = check_time(scene, sim, key, scene->snapshots[i].at, err);
    }
    return rc;
}

/* Removes the temporaries an earlier run left in dir when it was killed
 * (io/csv.h's "<file>.tmp-<pid>", the movie's too) whose process is gone;
 * a run still going keeps its own. */
static void remove_stale_temporaries(const char *dir)
{
    DIR *d = opendir(dir);
    for (struct dirent *e; d != NULL && (e = readdir(d)) != NULL;) {
        const char *t = strstr(e->d_name, ".tmp-");
        if (t == NULL || t[5] == '\0' || strspn(t + 5, "0123456789") != strlen(t + 5))
            continue;
        long pid = strtol(t + 5, NULL, 10);
        if (pid > 0 && kill((pid_t)pid, 0) != 0 && errno == ESRCH) {
            char path[2048];
            snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
            remove(path);
        }
    }
    if (d != NULL)
        closedir(d);
}

/* DIR/run.status, written whole: what the folder's outputs are. "running"
 * and a line "pid N" from the start (a run killed outright leaves it so),
 * then "complete", "interrupted: ..." or "failed: ...". */
static int mark(const char *dir, const char *state, const char *why, anet_error *err)
{
    char path[2048];
    snprintf(path, sizeof path, "%s/run.status", dir);
    anet_atomic a;
    int rc = anet_atomic_open(&a, path, err);
    if (rc != ANET_OK)
        return rc;
    fprintf(a.f, "%s%s%s\n", state, why != NULL ? ": " : "", why != NULL ? why : "");
    if (strcmp(state, "running") == 0)
        fprintf(a.f, "pid %ld\n", (long)getpid());
    return anet_atomic_commit(&a, err);
}

/* What DIR/run.status says: its first line into state (size n; "" when
 * there is none) and the pid of a run that says it is running (0 else). */
static void read_status(const char *dir, char *state, size_t n, long *pid)
{
    char path[2048], line[256];
    snprintf(path, sizeof path, "%s/run.status", dir);
    state[0] = '\0';
    *pid = 0;
    FILE *f = fopen(path, "r");
    if (f == NULL)
        return;
    if (fgets(state, (int)n, f) != NULL)
        state[strcspn(state, "\n")] = '\0';
    if (fgets(line, sizeof line, f) != NULL && strncmp(state, "running", 7) == 0)
        sscanf(line, "pid %ld", pid);
    fclose(f);
}

/* The checkpoint folder of a run in dir, and its state file. */
static void checkpoint_paths(const char *dir, char *folder, size_t n1, char *file, size_t n2)
{
    snprintf(folder, n1, "%s/checkpoint", dir);
    snprintf(file, n2, "%s/checkpoint/state.anet", dir);
}

int anet_run_can_resume(const char *outdir)
{
    char folder[1100], file[1200];
    checkpoint_paths(outdir, folder, sizeof folder, file, sizeof file);
    return access(file, F_OK) == 0;
}

/* Removes the checkpoint folder: its state and the movie's parts. */
static void remove_checkpoint(const char *folder)
{
    DIR *d = opendir(folder);
    for (struct dirent *e; d != NULL && (e = readdir(d)) != NULL;) {
        if (strcmp(e->d_name, "state.anet") != 0 && strncmp(e->d_name, "movie-", 6) != 0 &&
            strstr(e->d_name, ".tmp-") == NULL)
            continue;
        char path[2400];
        snprintf(path, sizeof path, "%s/%s", folder, e->d_name);
        remove(path);
    }
    if (d != NULL)
        closedir(d);
    rmdir(folder);
}

/* Whether process pid is an anet that runs (not one that has ended and
 * not been waited for, and not another program that got its number): by
 * /proc/PID/stat's name and state, or where there is no /proc, by kill. */
static int anet_alive(long pid)
{
    char path[64], line[512];
    snprintf(path, sizeof path, "/proc/%ld/stat", pid);
    FILE *f = fopen(path, "r");
    if (f == NULL)
        return access("/proc/self/stat", F_OK) != 0 && (kill((pid_t)pid, 0) == 0 || errno == EPERM);
    const char *got = fgets(line, sizeof line, f);
    fclose(f);
    const char *name = got != NULL ? strchr(line, '(') : NULL,
               *end = got ? strrchr(line, ')') : NULL;
    if (name == NULL || end == NULL || end[1] != ' ')
        return 0;
    return end - name - 1 == 4 && strncmp(name + 1, "anet", 4) == 0 && end[2] != 'Z' &&
           end[2] != 'X';
}

/* Whether the folder can take this run: no other anet writing it (one that
 * is ending, as a sweep's run killed with its sweep, gets 2 s), and, for
 * a new run, no interrupted run that could go on (unless desc->restart). */
static int check_folder(const anet_run_desc *desc, const char *ck_file, anet_error *err)
{
    char state[200];
    long pid;
    read_status(desc->outdir, state, sizeof state, &pid);
    const int other = pid > 0 && pid != (long)getpid();
    for (int i = 0; other && i < 40 && anet_alive(pid); i++) {
        struct timespec ts = {0, 50000000};
        nanosleep(&ts, NULL);
    }
    if (other && anet_alive(pid))
        return anet_error_set(err, ANET_EINPUT,
                              "%s: another anet (pid %ld) is running there (run.status); wait "
                              "for it, or stop it, or use another folder",
                              desc->outdir, pid);
    const int has_ck = access(ck_file, F_OK) == 0;
    if (desc->resume && !has_ck && strcmp(state, "complete") == 0)
        return anet_error_set(err, ANET_EINPUT,
                              "%s: the run there is complete (run.status): nothing to resume",
                              desc->outdir);
    if (desc->resume && !has_ck && state[0] == '\0')
        return anet_error_set(err, ANET_EINPUT, "%s: no run to resume there (no run.status)",
                              desc->outdir);
    if (!desc->resume && !desc->restart && has_ck)
        return anet_error_set(err, ANET_EINPUT,
                              "%s holds a run that was stopped and can go on (run.status: %s): "
                              "resume it with `anet run --resume %s`, or start it over with "
                              "--restart (its outputs are then written anew)",
                              desc->outdir, state[0] != '\0' ? state : "none", desc->outdir);
    return ANET_OK;
}

/* A checkpoint's context: what it saves. */
typedef struct {
    run_outputs *outs;
    anet_images *images;
    char folder[1100], file[1200];
    unsigned long scene_crc;
    uint64_t scene_len;
} checkpointer;

/* The section "RUN ": the anet that wrote it and the scene it ran. */
static void save_run(const checkpointer *c, anet_blob *b)
{
    anet_blob_begin(b, "RUN ");
    anet_blob_u32(b, (uint32_t)strlen(ANET_VERSION));
    anet_blob_bytes(b, ANET_VERSION, strlen(ANET_VERSION));
    anet_blob_u32(b, (uint32_t)c->scene_crc);
    anet_blob_u64(b, c->scene_len);
    anet_blob_end(b);
}

static int write_checkpoint(void *ctx, const anet_sim *sim, anet_error *err)
{
    checkpointer *c = ctx;
    anet_blob b;
    anet_blob_init(&b);
    save_run(c, &b);
    int rc = run_outputs_checkpoint(c->outs, &b, err);
    if (rc == ANET_OK && c->images != NULL)
        rc = anet_images_checkpoint(c->images, err);
    if (rc == ANET_OK && anet_sim_save(sim, &b) != ANET_OK)
        rc = anet_error_set(err, ANET_ENOMEM, "%s: out of memory for the checkpoint", c->file);
    if (rc == ANET_OK && c->images != NULL) {
        anet_blob_begin(&b, "IMGS");
        anet_images_save(c->images, &b);
        anet_blob_end(&b);
    }
    if (rc == ANET_OK)
        rc = anet_ckpt_write(c->file, &b, err);
    anet_blob_free(&b);
    return rc;
}

/* Reads the checkpoint of c (into *file: free it) and checks that this
 * anet wrote it for this scene. */
static int read_checkpoint(const checkpointer *c, unsigned char **file,
                           const unsigned char **payload, size_t *n, anet_error *err)
{
    int rc = anet_ckpt_read(c->file, file, payload, n, err);
    if (rc != ANET_OK)
        return rc;
    anet_blob_in r;
    char version[64] = "";
    if (!anet_blob_section(*payload, *n, "RUN ", &r))
        return anet_error_set(err, ANET_EINPUT, "%s: corrupt checkpoint: no section 'RUN '",
                              c->file);
    uint32_t len = anet_blob_get_u32(&r);
    if (len < sizeof version)
        anet_blob_get(&r, version, len);
    unsigned long crc = anet_blob_get_u32(&r);
    uint64_t scene_len = anet_blob_get_u64(&r);
    if (r.failed || len >= sizeof version)
        return anet_error_set(err, ANET_EINPUT, "%s: corrupt checkpoint: section 'RUN '", c->file);
    if (strcmp(version, ANET_VERSION) != 0)
        return anet_error_set(err, ANET_EINPUT,
                              "%s: written by anet %s; this is anet %s, whose numbers may "
                              "differ: finish the run with anet %s, or start it over with "
                              "--restart",
                              c->file, version, ANET_VERSION, version);
    if (crc != c->scene_crc || scene_len != c->scene_len)
        return anet_error_set(err, ANET_EINPUT,
                              "%s: a checkpoint of another scene than this one (its resolved "
                              "text differs from the run's resolved.scene): resume with the "
                              "scene and --set options the run began with, or with none "
                              "(`anet run --resume DIR` reads DIR/resolved.scene)",
                              c->file);
    return ANET_OK;
}

static int write_resolved(const anet_scene *scene, const anet_sim *sim, const anet_run_desc *desc,
                          anet_error *err)
{
    char path[1100];
    out_path(path, sizeof path, desc->outdir, "resolved.scene");
    anet_atomic a;
    int rc = anet_atomic_open(&a, path, err);
    if (rc != ANET_OK)
        return rc;
    fprintf(a.f,
            "# Resolved scene written by anet %s: every key, defaults filled in.\n"
            "# source: %s\n# command: %s\n"
            "# seeds: network.seed = %llu, network.jitter_seed = %llu, activity.seed = %llu, "
            "activity.pattern_seed = %llu\n"
            "# built: %d nodes, %d bonds, %d active links (phi = %.6g), %d active nodes; "
            "force kernel %s\n"
            "# reproduce: anet run resolved.scene -o DIR\n",
            ANET_VERSION, scene->source, desc->command_line ? desc->command_line : "",
            (unsigned long long)scene->network.seed, (unsigned long long)scene->network.jitter_seed,
            (unsigned long long)scene->activity.seed,
            (unsigned long long)scene->activity.pattern_seed, sim->lat->n_nodes, sim->lat->n_bonds,
            sim->n_links, sim->lat->n_bonds > 0 ? (double)sim->n_links / sim->lat->n_bonds : 0.0,
            sim->n_active_nodes, anet_forces_kernel(anet_stepper_forces(sim->stepper)));
    if (sim->auto_reason[0] != '\0')
        fprintf(a.f, "# dynamics.method = \"auto\" picked %s at dt = %g: %s\n",
                anet_stepper_type_of(sim->stepper)->name, sim->dt, sim->auto_reason);
    fputc('\n', a.f);
    if (anet_scene_write(scene, a.f) != ANET_OK) {
        anet_atomic_abort(&a);
        return anet_error_set(err, ANET_EIO, "%s: cannot write", path);
    }
    return anet_atomic_commit(&a, err);
}

int anet_run_scene(const anet_scene *scene, anet_sim *sim, const anet_run_desc *desc,
                   anet_error *err)
{
    const anet_scene_outputs *out = &scene->outputs;
    anet_observer obs[6];
    int n_obs = 0;
    anet_images *images = NULL;
    run_outputs *outs = NULL;
    checkpointer ck = {0};
    unsigned char *ck_data = NULL;
    const unsigned char *ck_payload = NULL;
    size_t ck_n = 0;
    const int checkpoints = out->checkpoint.enabled;
    checkpoint_paths(desc->outdir, ck.folder, sizeof ck.folder, ck.file, sizeof ck.file);
    if (desc->resumed_at != NULL)
        *desc->resumed_at = -1;

    int rc = anet_run_validate(scene, sim, err);
    if (rc == ANET_OK)
        rc = anet_run_check_stability(scene, sim, err);
    if (rc == ANET_OK)
        rc = anet_mkdirs(desc->outdir, err);
    if (rc == ANET_OK)
        rc = check_folder(desc, ck.file, err);
    if (rc == ANET_OK) {
        remove_stale_temporaries(desc->outdir);
        remove_stale_temporaries(ck.folder);
        char *text = anet_scene_text(scene);
        if (text == NULL)
            rc = anet_error_set(err, ANET_ENOMEM, "out of memory");
        else {
            ck.scene_len = strlen(text);
            ck.scene_crc = anet_crc32(0, text, ck.scene_len);
            free(text);
        }
    }
    /* resuming: the state the checkpoint saved; a run stopped before its
     * first checkpoint starts over */
    const int resuming = rc == ANET_OK && desc->resume && access(ck.file, F_OK) == 0;
    if (resuming && (rc = read_checkpoint(&ck, &ck_data, &ck_payload, &ck_n, err)) == ANET_OK &&
        (rc = anet_sim_restore(sim, ck_payload, ck_n, ck.file, err)) == ANET_OK &&
        desc->resumed_at != NULL)
        *desc->resumed_at = sim->step;
    if (rc == ANET_OK && !resuming)
        remove_checkpoint(ck.folder); /* of a run started over (--restart) */
    if (rc == ANET_OK && checkpoints)
        rc = anet_mkdirs(ck.folder, err);
    /* a new run says so at once; a resumed one once it has checked that it
     * can go on (a refusal leaves the folder as it was) */
    int marked =
        rc == ANET_OK && !resuming && (rc = mark(desc->outdir, "running", NULL, err)) == ANET_OK;
    /* the images first: their fonts are opened now, so a missing one fails
     * before any other output is created */
    if (rc == ANET_OK && (scene->n_snapshots > 0 || out->movie.enabled || scene->n_heatmaps > 0)) {
        images = anet_images_alloc(scene, sim, desc->outdir, desc->gl_backend, err);
        if (images == NULL)
            rc = err->status;
        else if (checkpoints)
            anet_images_use_parts(images, ck.folder);
    }
    if (rc == ANET_OK && images != NULL && resuming) {
        anet_blob_in r;
        rc = anet_blob_section(ck_payload, ck_n, "IMGS", &r)
                 ? anet_images_restore(images, &r, ck.file, err)
                 : anet_error_set(err, ANET_EINPUT, "%s: corrupt checkpoint: no section 'IMGS'",
                                  ck.file);
    }
    if (rc == ANET_OK && !resuming) /* a resumed run keeps the one it began with */
        rc = write_resolved(scene, sim, desc, err);
    if (rc == ANET_OK)
        rc = run_outputs_open(&outs, scene, sim, desc->outdir, resuming ? ck_payload : NULL, ck_n,
                              ck.file, obs, &n_obs, err);
    free(ck_data);
    if (rc == ANET_OK && images != NULL) {
        obs[n_obs++] = anet_images_observer(images);
        if (scene->n_heatmaps > 0)
            obs[n_obs++] = anet_images_heat_observer(images);
    }
    ck.outs = outs;
    ck.images = images;
    anet_sim_hooks hooks = {desc->progress,
                            desc->progress_ctx,
                            checkpoints ? write_checkpoint : NULL,
                            &ck,
                            out->checkpoint.every,
                            NULL,
                            NULL};
    run_outputs_switch_hook(outs, &hooks);
    if (rc == ANET_OK && resuming)
        marked = (rc = mark(desc->outdir, "running", NULL, err)) == ANET_OK;
    const int ran = rc == ANET_OK;
    if (ran)
        rc = anet_sim_run(sim, obs, n_obs, &hooks, err);
    if (rc == ANET_OK) {
        rc = anet_images_finish(images, err);
    } else if (rc == ANET_EINTR) { /* interrupted: the movie so far, playable */
        anet_error e;
        anet_error_reset(&e);
        anet_images_finish(images, &e);
    }
    if (desc->images_seconds != NULL)
        *desc->images_seconds = anet_images_seconds(images);
    anet_images_free(images);
    int rc2 = run_outputs_close(outs, err);
    if (rc == ANET_OK && rc2 != ANET_OK)
        rc = err->status;
    /* a run that completed, or failed in its numbers or its input, has
     * nothing to go on from; a stopped one, or one that ran out of disk or
     * memory, keeps its checkpoint */
    if (ran && (rc == ANET_OK || rc == ANET_ENUMERIC || rc == ANET_EINPUT))
        remove_checkpoint(ck.folder);
    if (marked) {
        anet_error scratch;
        anet_error_reset(&scratch);
        mark(desc->outdir,
             rc == ANET_OK      ? "complete"
             : rc == ANET_EINTR ? "interrupted"
                                : "failed",
             rc == ANET_OK ? NULL : err->text, &scratch);
    }
    return rc;
}
