/* movie_presets: the x264 preset and crf study of anet's movies
 * (scripts/movie_presets.sh, docs/movies.md "Presets and crf").
 *
 *   movie_presets frames DIR [SCENE] [--set KEY=VALUE]...
 *       runs SCENE (without it: the built-in default scene, Mov1) as
 *       `anet run` does (anet_run_scene, outputs under DIR/run) and writes
 *       every frame the run hands to its movie encoder as
 *       DIR/frame_NNNN.png (8-bit RGBA, top row first): the bytes
 *       anet_movie_frame receives, before any colour conversion.
 *   movie_presets encode [--presets P1,P2,...] [--crfs C1,C2,...]
 *                        [--settings P1:C1,P2:C2,...] [--threads T1,T2,...]
 *                        [--reps N] [--fps F] [--keep DIR] NAME=DIR...
 *       holds the frames of each DIR (frame_NNNN.png, as `frames` wrote
 *       them) in memory and encodes every movie x preset x crf x threads
 *       (with --settings: every movie x those preset:crf pairs x threads)
 *       N times through src/io/movie.h (anet_movie_open, anet_movie_frame
 *       per frame, anet_movie_close: anet's own encoder path, its settings
 *       but the preset, crf and threads), the jobs of each repetition in
 *       an order of their own (shuffled), so a slow spell of the machine
 *       touches every setting. One CSV row per encode on stdout: movie,
 *       preset, crf, threads, rep, frames, width, height, seconds (wall
 *       clock from the first anet_movie_frame to the return of
 *       anet_movie_close), fps (frames / seconds), cpu_seconds (the whole
 *       process's CPU time over the same span: the encoder's and x264's
 *       threads), open_ms (anet_movie_open) and bytes (the file's size).
 *       The movies are written to DIR/NAME_PRESET_crfC_tT.mp4 (--keep,
 *       default "."), each repetition over the last (the same bytes).
 *
 * The frames are taken by the linker: the program is linked with
 * --wrap=anet_movie_open,--wrap=anet_movie_frame (CMakeLists.txt), so the
 * calls src/run/images.c makes into src/io/movie.c land in the two
 * __wrap_ functions below, which pass them on to the real ones and, in
 * `frames`, keep a copy of each frame. anet's code is run unchanged.
 */
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "core/error.h"
#include "io/movie.h"
#include "io/png.h"
#include "run/run.h"
#include "scene/scene.h"
#include "sim/sim.h"

#define MAX_LIST   16
#define MAX_MOVIES 8
#define MAX_FRAMES 2000

/* ---- the frames, taken as the run hands them to the encoder ----------- */

anet_movie *__real_anet_movie_open(const char *path, const anet_movie_desc *desc, anet_error *err);
int __real_anet_movie_frame(anet_movie *m, const unsigned char *rgba, anet_error *err);
anet_movie *__wrap_anet_movie_open(const char *path, const anet_movie_desc *desc, anet_error *err);
int __wrap_anet_movie_frame(anet_movie *m, const unsigned char *rgba, anet_error *err);

static struct {
    const char *dir; /* NULL: no frames are kept (encode) */
    int width, height;
    int n;
} capture;

anet_movie *__wrap_anet_movie_open(const char *path, const anet_movie_desc *desc, anet_error *err)
{
    if (capture.dir != NULL) {
        capture.width = desc->width;
        capture.height = desc->height;
    }
    return __real_anet_movie_open(path, desc, err);
}

int __wrap_anet_movie_frame(anet_movie *m, const unsigned char *rgba, anet_error *err)
{
    if (capture.dir != NULL) {
        char path[1200];
        snprintf(path, sizeof path, "%s/frame_%04d.png", capture.dir, capture.n);
        int rc = anet_png_write(path, rgba, capture.width, capture.height, 4 * capture.width, 4,
                                NULL, 0, err);
        if (rc != ANET_OK)
            return rc;
        capture.n++;
    }
    return __real_anet_movie_frame(m, rgba, err);
}

static int fail(const anet_error *err)
{
    fprintf(stderr, "movie_presets: %s\n", err->text[0] ? err->text : "failed");
    return 1;
}

static int usage(void)
{
    fprintf(stderr,
            "usage: movie_presets frames DIR [SCENE] [--set KEY=VALUE]...\n"
            "       movie_presets encode [--presets P,...] [--crfs C,...] [--settings P:C,...]\n"
            "                            [--threads T,...] [--reps N] [--fps F] [--keep DIR]\n"
            "                            NAME=DIR...\n");
    return 2;
}

static int cmd_frames(int argc, char **argv)
{
    if (argc < 3)
        return usage();
    const char *dir = argv[2], *scene_path = NULL;
    const char *sets[64];
    int n_sets = 0;
    for (int i = 3; i < argc; i++) {
        if (strcmp(argv[i], "--set") == 0 && i + 1 < argc && n_sets < 64)
            sets[n_sets++] = argv[++i];
        else if (argv[i][0] != '-' && scene_path == NULL)
            scene_path = argv[i];
        else
            return usage();
    }
    anet_error err;
    anet_error_reset(&err);
    if (mkdir(dir, 0755) != 0 && errno != EEXIST) {
        fprintf(stderr, "movie_presets: %s: cannot create: %s\n", dir, strerror(errno));
        return 1;
    }
    anet_scene *scene = anet_scene_load(scene_path, sets, n_sets, &err);
    if (scene == NULL)
        return fail(&err);
    if (!scene->outputs.movie.enabled) {
        anet_scene_free(scene);
        fprintf(stderr, "movie_presets: the scene has no outputs.movie\n");
        return 1;
    }
    anet_sim *sim = anet_sim_alloc(scene, &err);
    if (sim == NULL) {
        anet_scene_free(scene);
        return fail(&err);
    }
    char outdir[1200];
    snprintf(outdir, sizeof outdir, "%s/run", dir);
    anet_run_desc desc = {.outdir = outdir, .command_line = "movie_presets frames", .restart = 1};
    capture.dir = dir;
    int rc = anet_run_scene(scene, sim, &desc, &err);
    capture.dir = NULL;
    anet_sim_free(sim);
    anet_scene_free(scene);
    if (rc != ANET_OK)
        return fail(&err);
    printf("%d frames of %d x %d in %s\n", capture.n, capture.width, capture.height, dir);
    return 0;
}

/* ---- encoding the frames at every setting ----------------------------- */

typedef struct {
    const char *name;
    int n, width, height;
    unsigned char **rgba;
} movie_frames;

static void frames_free(movie_frames *mf)
{
    for (int i = 0; i < mf->n; i++)
        free(mf->rgba[i]);
    free(mf->rgba);
    mf->rgba = NULL;
    mf->n = 0;
}

/* DIR/frame_0000.png, frame_0001.png, ... up to the first missing one. */
static int frames_load(movie_frames *mf, const char *dir, anet_error *err)
{
    if ((mf->rgba = calloc(MAX_FRAMES, sizeof *mf->rgba)) == NULL)
        return anet_error_set(err, ANET_ENOMEM, "out of memory");
    for (int i = 0; i < MAX_FRAMES; i++) {
        char path[1200];
        snprintf(path, sizeof path, "%s/frame_%04d.png", dir, i);
        struct stat st;
        if (stat(path, &st) != 0)
            break;
        anet_png_image img = {0};
        if (anet_png_read(path, &img, err) != ANET_OK)
            return err->status;
        if (i == 0) {
            mf->width = img.width;
            mf->height = img.height;
        } else if (img.width != mf->width || img.height != mf->height) {
            anet_png_image_free(&img);
            return anet_error_set(err, ANET_EINPUT, "%s: %d x %d, not %d x %d as frame 0", path,
                                  img.width, img.height, mf->width, mf->height);
        }
        mf->rgba[i] = img.rgba; /* kept: the frame's pixels */
        img.rgba = NULL;
        anet_png_image_free(&img);
        mf->n = i + 1;
    }
    if (mf->n == 0)
        return anet_error_set(err, ANET_EINPUT, "%s: no frame_0000.png", dir);
    return ANET_OK;
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

typedef struct {
    double seconds, cpu, open_ms;
    long bytes;
} encode_result;

/* One movie of frames mf[0..n-1] at desc into path, timed. */
static int encode_once(const movie_frames *mf, int n, const anet_movie_desc *desc, const char *path,
                       encode_result *res, anet_error *err)
{
    double o0 = wall_now();
    anet_movie *m = anet_movie_open(path, desc, err);
    if (m == NULL)
        return err->status;
    double c0 = cpu_now(), t0 = wall_now();
    for (int i = 0; i < n; i++)
        if (anet_movie_frame(m, mf->rgba[i], err) != ANET_OK) {
            anet_movie_abort(m);
            return err->status;
        }
    int rc = anet_movie_close(m, err);
    res->seconds = wall_now() - t0;
    res->cpu = cpu_now() - c0;
    res->open_ms = 1e3 * (t0 - o0);
    if (rc != ANET_OK)
        return rc;
    struct stat st;
    res->bytes = stat(path, &st) == 0 ? (long)st.st_size : -1;
    return ANET_OK;
}

/* A comma-separated list into items[0..] (at most MAX_LIST); the count, or
 * -1 when it is empty or too long. The text is cut in place. */
static int split_list(char *text, char **items)
{
    int n = 0;
    for (char *tok = strtok(text, ","); tok != NULL; tok = strtok(NULL, ",")) {
        if (n == MAX_LIST)
            return -1;
        items[n++] = tok;
    }
    return n > 0 ? n : -1;
}

static int whole(const char *s, int lo, int hi, int *out)
{
    char *end;
    errno = 0;
    long v = strtol(s, &end, 10);
    if (errno != 0 || end == s || *end != '\0' || v < lo || v > hi)
        return -1;
    *out = (int)v;
    return 0;
}

typedef struct {
    int movie, preset, crf, threads; /* indices into the lists */
} job;

static int cmd_encode(int argc, char **argv)
{
    char presets_text[256] = "ultrafast,superfast,veryfast,faster,fast,medium,slow";
    char crfs_text[256] = "14,17,20,23,26,30", threads_text[256] = "0", settings_text[256] = "";
    char *preset[MAX_LIST], *crf_s[MAX_LIST], *threads_s[MAX_LIST];
    int crf[MAX_LIST], threads[MAX_LIST], reps = 3, fps = 30;
    const char *keep = ".";
    movie_frames mf[MAX_MOVIES] = {{0}};
    const char *mdir[MAX_MOVIES];
    int n_movies = 0;
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        char *eq = strchr(a, '=');
        if (a[0] != '-' && eq != NULL && eq != a && n_movies < MAX_MOVIES) {
            *eq = '\0';
            mf[n_movies].name = a;
            mdir[n_movies++] = eq + 1;
            continue;
        }
        if (v == NULL)
            return usage();
        i++;
        if (strcmp(a, "--presets") == 0)
            snprintf(presets_text, sizeof presets_text, "%s", v);
        else if (strcmp(a, "--crfs") == 0)
            snprintf(crfs_text, sizeof crfs_text, "%s", v);
        else if (strcmp(a, "--settings") == 0)
            snprintf(settings_text, sizeof settings_text, "%s", v);
        else if (strcmp(a, "--threads") == 0)
            snprintf(threads_text, sizeof threads_text, "%s", v);
        else if (strcmp(a, "--keep") == 0)
            keep = v;
        else if (strcmp(a, "--reps") == 0 && whole(v, 1, 100, &reps) == 0)
            continue;
        else if (strcmp(a, "--fps") == 0 && whole(v, 1, 240, &fps) == 0)
            continue;
        else
            return usage();
    }
    /* --settings P:C,...: those pairs (preset[k], crf[k]); else every
     * preset with every crf */
    int paired = settings_text[0] != '\0', n_presets, n_crfs;
    if (paired) {
        n_presets = n_crfs = split_list(settings_text, preset);
        for (int k = 0; k < n_presets; k++) {
            char *colon = strchr(preset[k], ':');
            if (colon == NULL)
                return usage();
            *colon = '\0';
            crf_s[k] = colon + 1;
        }
    } else {
        n_presets = split_list(presets_text, preset);
        n_crfs = split_list(crfs_text, crf_s);
    }
    int n_threads = split_list(threads_text, threads_s);
    if (n_movies == 0 || n_presets < 0 || n_crfs < 0 || n_threads < 0)
        return usage();
    for (int k = 0; k < n_crfs; k++)
        if (whole(crf_s[k], 0, 51, &crf[k]) != 0)
            return usage();
    for (int k = 0; k < n_threads; k++)
        if (whole(threads_s[k], 0, 128, &threads[k]) != 0)
            return usage();

    anet_error err;
    anet_error_reset(&err);
    int rc = ANET_OK;
    for (int k = 0; k < n_movies && rc == ANET_OK; k++) {
        rc = frames_load(&mf[k], mdir[k], &err);
        if (rc == ANET_OK)
            fprintf(stderr, "movie_presets: %s: %d frames of %d x %d\n", mf[k].name, mf[k].n,
                    mf[k].width, mf[k].height);
    }
    int n_jobs = n_movies * n_presets * (paired ? 1 : n_crfs) * n_threads;
    job *jobs = malloc((size_t)n_jobs * sizeof *jobs);
    if (rc == ANET_OK && jobs == NULL)
        rc = anet_error_set(&err, ANET_ENOMEM, "out of memory");
    for (int j = 0, mo = 0; rc == ANET_OK && mo < n_movies; mo++)
        for (int p = 0; p < n_presets; p++)
            for (int c = 0; c < n_crfs; c++)
                for (int t = 0; t < n_threads && (!paired || c == p); t++)
                    jobs[j++] = (job){mo, p, c, t};

    /* a warm-up, not recorded: the encoder's first open in the process
     * (libx264's tables) and the frames' pages */
    if (rc == ANET_OK) {
        char path[1200];
        snprintf(path, sizeof path, "%s/.warmup.mp4", keep);
        anet_movie_desc d = {mf[0].width, mf[0].height, fps, 20, "veryfast", 0};
        encode_result res;
        rc = encode_once(&mf[0], mf[0].n < 30 ? mf[0].n : 30, &d, path, &res, &err);
        remove(path);
    }
    if (rc == ANET_OK)
        printf("movie,preset,crf,threads,rep,frames,width,height,seconds,fps,cpu_seconds,open_ms,"
               "bytes\n");
    unsigned long long lcg = 0x9e3779b97f4a7c15ULL;
    for (int r = 0; rc == ANET_OK && r < reps; r++) {
        /* this repetition's order: a Fisher-Yates shuffle */
        for (int j = n_jobs - 1; j > 0; j--) {
            lcg = lcg * 6364136223846793005ULL + 1442695040888963407ULL;
            int s = (int)((lcg >> 33) % (unsigned long long)(j + 1));
            job tmp = jobs[j];
            jobs[j] = jobs[s];
            jobs[s] = tmp;
        }
        for (int j = 0; rc == ANET_OK && j < n_jobs; j++) {
            const job *jb = &jobs[j];
            const movie_frames *m = &mf[jb->movie];
            anet_movie_desc d = {m->width,     m->height,          fps,
                                 crf[jb->crf], preset[jb->preset], threads[jb->threads]};
            char path[1200];
            snprintf(path, sizeof path, "%s/%s_%s_crf%d_t%d.mp4", keep, m->name, preset[jb->preset],
                     crf[jb->crf], threads[jb->threads]);
            encode_result res;
            if ((rc = encode_once(m, m->n, &d, path, &res, &err)) != ANET_OK)
                break;
            printf("%s,%s,%d,%d,%d,%d,%d,%d,%.4f,%.2f,%.4f,%.2f,%ld\n", m->name, preset[jb->preset],
                   crf[jb->crf], threads[jb->threads], r + 1, m->n, m->width, m->height,
                   res.seconds, m->n / res.seconds, res.cpu, res.open_ms, res.bytes);
            fflush(stdout);
        }
        fprintf(stderr, "movie_presets: repetition %d of %d done\n", r + 1, reps);
    }
    free(jobs);
    for (int k = 0; k < n_movies; k++)
        frames_free(&mf[k]);
    return rc == ANET_OK ? 0 : fail(&err);
}

int main(int argc, char **argv)
{
    if (argc >= 2 && strcmp(argv[1], "frames") == 0)
        return cmd_frames(argc, argv);
    if (argc >= 2 && strcmp(argv[1], "encode") == 0)
        return cmd_encode(argc, argv);
    return usage();
}
