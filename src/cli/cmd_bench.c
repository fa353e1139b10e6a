/* anet bench: speed figures printed as `key: value` lines (docs/benchmarks.md).
 *
 *   anet bench [--steps N] [--rows R] [--cols C] [--method NAME]
 *       the study's Heun step (or NAME) on the R x C uniform sheet
 *   anet bench --movie
 *       filming the default scene (Mov1, 50 x 50 active core): 300 frames of
 *       the movie's 1280 x 720 at its settings (by default crf 9, veryfast;
 *       encoder threads 0), wall clock, best of 3: render_fps (a frame drawn as
 *       the movie draws it: anet_renderer_draw at the movie's samples, "auto"
 *       = 1 for links, and the overlay text), encode_fps (anet_movie_frame on the pre-rendered
 * frames, open to close), movie_fps (the pipeline: 10 steps of the simulation, draw,
 * anet_movie_frame, per frame) and pipeline_over_encoder (time of the pipeline over time of the
 * encoder alone). Holds the 300 frames in memory (1.1 GB); writes its movies under /tmp and removes
 *       them. Takes no other option.
 *   anet bench --render [--rows R] [--cols C] [--frames N] [--steps S] [--out DIR]
 *       a 1280 x 720 frame of the R x C sheet (default 1000 x 1000) drawn link
 *       by link and as its triangles (the links' level of detail): frames per
 *       second each way, and the two frames compared (src/cli/bench_render.c).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <time.h>
#include <unistd.h>

#include "cli/cli.h"
#include "core/team.h"
#include "io/movie.h"
#include "render/render.h"
#include "render/text.h"
#include "run/images.h"
#include "sim/sim.h"

#define REPS 5

/* CPU time of this thread: unlike wall time, it does not count the time the
 * thread waits while other processes run on a busy machine. */
static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

static int by_value(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* Fills t[0..REPS-1] sorted: t[0] is the best repetition, t[REPS/2] the median. */
static void sort_times(double *t)
{
    qsort(t, REPS, sizeof *t, by_value);
}

/* anet_sim_advance up to step `to`: ANET_OK, or the status of the step
 * that failed with err saying so (there is then nothing to time). */
static int bench_advance(anet_sim *sim, int64_t to, anet_error *err)
{
    int rc = anet_sim_advance(sim, to);
    if (rc != ANET_OK)
        return anet_error_set(err, rc,
                              "bench: %s at t = %.10g (step %lld): '%s' could not finish its step",
                              anet_status_message(rc), sim->step * sim->dt, (long long)sim->step,
                              anet_stepper_type_of(sim->stepper)->name);
    return ANET_OK;
}

/* ---- anet bench --movie ---------------------------------------------- */

#define MOVIE_FRAMES 300
#define MOVIE_REPS   3
#define MOVIE_WARMUP 2000 /* steps before the frames: t = 20, the core pulling */
#define MOVIE_STRIDE 10   /* steps between two frames */

typedef struct {
    anet_scene *scene;
    anet_sim *sim;
    int n_links;
    int *a, *b, *link_of; /* kept bonds, and the active-link index of each (-1: passive) */
    unsigned char *cat;   /* categories, MOVIE_FRAMES rows of n_links, and one live row */
    double *x, *y;        /* positions, MOVIE_FRAMES rows of n_nodes */
    unsigned char **frames;
    unsigned char *rgba;
    anet_renderer *r;
    anet_text *font;         /* the movie's text, drawn on every frame as the movie does */
    anet_images_marks marks; /* its legend and scale bar */
    int width, height;
    anet_movie_desc md;
    int samples;
    char path[64];
} movie_bench;

static void movie_bench_free(movie_bench *mb)
{
    if (mb->frames != NULL)
        for (int i = 0; i < MOVIE_FRAMES; i++)
            free(mb->frames[i]);
    free(mb->frames);
    free(mb->a);
    free(mb->b);
    free(mb->link_of);
    free(mb->cat);
    free(mb->x);
    free(mb->y);
    free(mb->rgba);
    anet_renderer_free(mb->r);
    anet_text_free(mb->font);
    anet_cli_release(mb->scene, mb->sim);
}

/* The categories of the links now (passive, active ON, active OFF) into cat. */
static void movie_categories(const movie_bench *mb, unsigned char *cat)
{
    const unsigned char *on = anet_switching_states(mb->sim->sw);
    for (int l = 0; l < mb->n_links; l++)
        cat[l] = mb->link_of[l] < 0   ? ANET_LINK_PASSIVE
                 : on[mb->link_of[l]] ? ANET_LINK_ACTIVE_ON
                                      : ANET_LINK_ACTIVE_OFF;
}

static int movie_draw(movie_bench *mb, const double *x, const double *y, const unsigned char *cat,
                      unsigned char *rgba, anet_error *err)
{
    anet_draw_list dl = {0};
    dl.n_nodes = mb->sim->lat->n_nodes;
    dl.x = x;
    dl.y = y;
    dl.n_links = mb->n_links;
    dl.a = mb->a;
    dl.b = mb->b;
    dl.category = cat;
    int rc = anet_renderer_draw(mb->r, &dl, rgba, err);
    const anet_scene_picture *pic = &mb->scene->outputs.movie.pic;
    anet_overlay_values v = {mb->sim->step * mb->sim->dt, mb->scene->activity.force, 12.345,
                             mb->sim->step, 0};
    if (rc == ANET_OK && mb->font != NULL)
        rc = anet_images_annotate(mb->font, pic, &mb->marks, &v, rgba, mb->width, mb->height, err);
    return rc;
}

/* The scene, its sim warmed up, the draw list's links (kept bonds, as
 * src/run/images.c builds them: there is no exported builder), the renderer
 * and the buffers. */
static int movie_bench_setup(movie_bench *mb, anet_error *err)
{
    if (anet_cli_build(NULL, NULL, 0, &mb->scene, &mb->sim, err) != ANET_OK)
        return err->status;
    const anet_lattice *lat = mb->sim->lat;
    const anet_scene_movie *mv = &mb->scene->outputs.movie;
    /* the default scene's movie; its documented defaults if it had none */
    int on = mv->enabled;
    mb->width = on ? mv->pic.width : 1280;
    mb->height = on ? mv->pic.height : 720;
    mb->md = (anet_movie_desc){mb->width,
                               mb->height,
                               on ? mv->fps : 30,
                               on ? mv->crf : ANET_MOVIE_DEFAULT_CRF,
                               on ? mv->preset : ANET_MOVIE_DEFAULT_PRESET,
                               0};
    snprintf(mb->path, sizeof mb->path, "/tmp/anet-bench-movie-%ld.mp4", (long)getpid());

    size_t m = (size_t)(lat->n_bonds > 0 ? lat->n_bonds : 1), pix = (size_t)mb->width * mb->height;
    mb->a = malloc(m * sizeof *mb->a);
    mb->b = malloc(m * sizeof *mb->b);
    mb->link_of = malloc(m * sizeof *mb->link_of);
    mb->cat = malloc((MOVIE_FRAMES + 1) * m);
    mb->x = malloc(MOVIE_FRAMES * lat->n_nodes * sizeof *mb->x);
    mb->y = malloc(MOVIE_FRAMES * lat->n_nodes * sizeof *mb->y);
    mb->rgba = malloc(pix * 4);
    mb->frames = calloc(MOVIE_FRAMES, sizeof *mb->frames);
    if (!mb->a || !mb->b || !mb->link_of || !mb->cat || !mb->x || !mb->y || !mb->rgba ||
        !mb->frames)
        return anet_error_set(err, ANET_ENOMEM, "bench: out of memory");
    for (int i = 0; i < MOVIE_FRAMES; i++) {
        if ((mb->frames[i] = malloc(pix * 4)) == NULL)
            return anet_error_set(err, ANET_ENOMEM, "bench: out of memory for %d frames",
                                  MOVIE_FRAMES);
    }
    for (int sl = 0, link = 0; sl < lat->n_slots; sl++) {
        if (!lat->slot_kept[sl])
            continue;
        mb->a[mb->n_links] = lat->slot_a[sl];
        mb->b[mb->n_links] = lat->slot_b[sl];
        mb->link_of[mb->n_links] = mb->sim->slot_active[sl] ? link++ : -1;
        mb->n_links++;
    }

    /* the renderer, showing the undeformed sheet with the margin (view "sheet") */
    anet_render_desc rd = {0};
    rd.width = mb->width;
    rd.height = mb->height;
    /* samples "auto" is 1 for a movie of the links (src/run/images.c) */
    rd.samples = on && mv->pic.samples > 0 ? mv->pic.samples : 1;
    mb->samples = rd.samples;
    rd.link_width = (float)(on ? mv->pic.link_width : 2.0);
    rd.node_radius = (float)(on ? mv->pic.node_radius : 0.0);
    static const anet_scene_picture no_colors; /* the scene's default colours */
    anet_images_colors(on ? &mv->pic : &no_colors, &rd);
    double x0 = lat->x0[0], x1 = x0, y0 = lat->y0[0], y1 = y0;
    for (int i = 1; i < lat->n_nodes; i++) {
        x0 = lat->x0[i] < x0 ? lat->x0[i] : x0;
        x1 = lat->x0[i] > x1 ? lat->x0[i] : x1;
        y0 = lat->y0[i] < y0 ? lat->y0[i] : y0;
        y1 = lat->y0[i] > y1 ? lat->y0[i] : y1;
    }
    double side = x1 - x0 > y1 - y0 ? x1 - x0 : y1 - y0;
    double pad = (on ? mv->pic.margin : 0.05) * (side > 1 ? side : 1);
    rd.view[0] = x0 - pad;
    rd.view[1] = x1 + pad;
    rd.view[2] = y0 - pad;
    rd.view[3] = y1 + pad;
    if ((mb->r = anet_renderer_alloc(&rd, err)) == NULL)
        return err->status;
    /* the legend and scale bar as src/run/images.c draws them on a movie of the links */
    if (on && mv->pic.legend && mv->color != ANET_COLOR_STRESS)
        for (int l = 0; l < mb->n_links; l++)
            mb->marks.legend |= mb->link_of[l] < 0 ? ANET_LEGEND_PASSIVE : ANET_LEGEND_ACTIVE;
    if (on && mv->pic.scale_bar && mv->pic.view == ANET_VIEW_SHEET)
        mb->marks.px_per_b =
            fmin(mb->width / (rd.view[1] - rd.view[0]), mb->height / (rd.view[3] - rd.view[2]));
    if (on && (mv->pic.overlay[0] != '\0' || mb->marks.legend || mb->marks.px_per_b > 0) &&
        (mb->font = anet_text_alloc(mv->pic.font, mv->pic.font_size, err)) == NULL)
        return err->status;

    /* the frames' states: MOVIE_STRIDE steps apart after the warm-up */
    anet_sim *sim = mb->sim;
    if (bench_advance(sim, sim->step + MOVIE_WARMUP, err) != ANET_OK)
        return err->status;
    size_t n = (size_t)lat->n_nodes;
    for (int i = 0; i < MOVIE_FRAMES; i++) {
        if (bench_advance(sim, sim->step + MOVIE_STRIDE, err) != ANET_OK)
            return err->status;
        memcpy(mb->x + i * n, sim->x, n * sizeof *sim->x);
        memcpy(mb->y + i * n, sim->y, n * sizeof *sim->y);
        movie_categories(mb, mb->cat + (size_t)i * mb->n_links);
    }
    /* the frames the encoder alone takes, drawn outside the clocks (which
     * also compiles the shaders and sizes the buffers) */
    for (int i = 0; i < MOVIE_FRAMES; i++)
        if (movie_draw(mb, mb->x + i * n, mb->y + i * n, mb->cat + (size_t)i * mb->n_links,
                       mb->frames[i], err) != ANET_OK)
            return err->status;
    return ANET_OK;
}

/* CPU time of the whole process (every thread: the renderer's, x264's). */
static double process_cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* (a) the recorded states drawn, renderer alone, into one image (as
 * src/run/images.c draws every frame into one). */
static int movie_time_render(movie_bench *mb, double *t, double *cpu, anet_error *err)
{
    size_t n = (size_t)mb->sim->lat->n_nodes;
    double c0 = process_cpu_now(), t0 = anet_cli_now();
    for (int i = 0; i < MOVIE_FRAMES; i++)
        if (movie_draw(mb, mb->x + i * n, mb->y + i * n, mb->cat + (size_t)i * mb->n_links,
                       mb->rgba, err) != ANET_OK)
            return err->status;
    *t = anet_cli_now() - t0;
    *cpu = process_cpu_now() - c0;
    return ANET_OK;
}

/* (b) a movie of the pre-rendered frames, open to close: the encoder alone;
 * (c) with live = 1, the pipeline: per frame MOVIE_STRIDE steps, the draw
 * and anet_movie_frame. *cpu: the process's CPU time, *wait: the time the
 * caller spent in anet_movie_frame, *size the file's bytes. */
static int movie_time_encode(movie_bench *mb, int live, double *t, double *cpu, double *wait,
                             long *size, anet_error *err)
{
    unsigned char *cat = mb->cat + (size_t)MOVIE_FRAMES * mb->n_links; /* the live row */
    double c0 = process_cpu_now(), t0 = anet_cli_now(), waited = 0;
    anet_movie *m = anet_movie_open(mb->path, &mb->md, err);
    if (m == NULL)
        return err->status;
    int rc = ANET_OK;
    for (int i = 0; i < MOVIE_FRAMES && rc == ANET_OK; i++) {
        const unsigned char *rgba = mb->frames[i];
        if (live && (rc = bench_advance(mb->sim, mb->sim->step + MOVIE_STRIDE, err)) == ANET_OK) {
            movie_categories(mb, cat);
            rc = movie_draw(mb, mb->sim->x, mb->sim->y, cat, mb->rgba, err);
            rgba = mb->rgba;
        }
        double w0 = anet_cli_now();
        if (rc == ANET_OK)
            rc = anet_movie_frame(m, rgba, err);
        waited += anet_cli_now() - w0;
    }
    if (rc != ANET_OK) {
        anet_movie_abort(m);
        return rc;
    }
    if (anet_movie_close(m, err) != ANET_OK)
        return err->status;
    *t = anet_cli_now() - t0;
    *cpu = process_cpu_now() - c0;
    *wait = waited;
    FILE *f = fopen(mb->path, "rb");
    *size = f != NULL && fseek(f, 0, SEEK_END) == 0 ? ftell(f) : -1;
    if (f != NULL)
        fclose(f);
    remove(mb->path);
    return ANET_OK;
}

static int bench_movie(void)
{
    anet_error err;
    anet_error_reset(&err);
    movie_bench mb = {0};
    double t_render[MOVIE_REPS], t_enc[MOVIE_REPS], t_pipe[MOVIE_REPS];
    double w_enc[MOVIE_REPS], w_pipe[MOVIE_REPS];
    double c_render[MOVIE_REPS], c_enc[MOVIE_REPS], c_pipe[MOVIE_REPS];
    long size = 0;
    int rc = movie_bench_setup(&mb, &err);
    /* interleaved, so a slow spell of the machine touches all three */
    for (int r = 0; r < MOVIE_REPS && rc == ANET_OK; r++) {
        rc = movie_time_render(&mb, &t_render[r], &c_render[r], &err);
        if (rc == ANET_OK)
            rc = movie_time_encode(&mb, 0, &t_enc[r], &c_enc[r], &w_enc[r], &size, &err);
        if (rc == ANET_OK)
            rc = movie_time_encode(&mb, 1, &t_pipe[r], &c_pipe[r], &w_pipe[r], &size, &err);
    }
    if (rc != ANET_OK) {
        remove(mb.path);
        movie_bench_free(&mb);
        return anet_cli_fail(&err);
    }
    /* the CPU times and waits of the best repetitions, before sorting the times */
    int br = 0, be = 0, bp = 0;
    for (int r = 1; r < MOVIE_REPS; r++) {
        br = t_render[r] < t_render[br] ? r : br;
        be = t_enc[r] < t_enc[be] ? r : be;
        bp = t_pipe[r] < t_pipe[bp] ? r : bp;
    }
    double cpu_render = c_render[br], cpu_enc = c_enc[be], cpu_pipe = c_pipe[bp];
    double wait_enc = w_enc[be], wait_pipe = w_pipe[bp];
    qsort(t_render, MOVIE_REPS, sizeof(double), by_value);
    qsort(t_enc, MOVIE_REPS, sizeof(double), by_value);
    qsort(t_pipe, MOVIE_REPS, sizeof(double), by_value);
    const double n = MOVIE_FRAMES;
    const anet_lattice *lat = mb.sim->lat;
    printf("movie: %d frames of %d x %d, %d fps, crf %d, %s, encoder threads 0 (x264's "
           "choice), queue of %d frames\n",
           MOVIE_FRAMES, mb.width, mb.height, mb.md.fps, mb.md.crf, mb.md.preset, ANET_MOVIE_SLOTS);
    printf("sheet: the default scene (%s): %d nodes, %d links drawn (%d active), %d steps "
           "between frames after %d\n",
           mb.scene->description, lat->n_nodes, mb.n_links, mb.sim->n_links, MOVIE_STRIDE,
           MOVIE_WARMUP);
    printf("renderer: %s; samples %d\n", anet_renderer_info(mb.r), mb.samples);
    printf("cpus: %ld\n", sysconf(_SC_NPROCESSORS_ONLN));
    printf("timing: wall clock, best of %d repetitions (median in brackets)\n", MOVIE_REPS);
    printf("movie_fps: %.1f (%.1f)\n", n / t_pipe[0], n / t_pipe[MOVIE_REPS / 2]);
    printf("render_fps: %.1f (%.1f)\n", n / t_render[0], n / t_render[MOVIE_REPS / 2]);
    printf("encode_fps: %.1f (%.1f)\n", n / t_enc[0], n / t_enc[MOVIE_REPS / 2]);
    printf("pipeline_over_encoder: %.2f\n", t_pipe[0] / t_enc[0]);
    printf("sequential_fps_estimate: %.1f\n", n / (t_render[0] + t_enc[0]));
    printf("ms_per_frame_waiting_in_movie_frame: %.2f encoder alone, %.2f pipeline\n",
           1e3 * wait_enc / n, 1e3 * wait_pipe / n);
    printf("cpu_ms_per_frame: %.1f render, %.1f encode, %.1f pipeline (all threads)\n",
           1e3 * cpu_render / n, 1e3 * cpu_enc / n, 1e3 * cpu_pipe / n);
    printf("movie_kB: %.0f\n", size / 1000.0);
    movie_bench_free(&mb);
    return 0;
}

/* ---- anet bench ------------------------------------------------------- */

typedef struct {
    long steps, rows, cols;
    long threads; /* --threads T: the threads' figures too (0: not asked) */
    const char *method;
    int movie; /* --movie: the movie's figures instead */
} options;

/* The options into o: ANET_OK, or ANET_EUSAGE with err set. --movie is
 * looked for first, as it takes no other option. */
static int parse(int argc, char **argv, options *o, anet_error *err)
{
    *o = (options){.steps = 20000, .rows = 50, .cols = 50, .method = "heun"};
    for (int i = 2; i < argc; i++)
        if (strcmp(argv[i], "--movie") == 0) {
            if (argc != 3)
                return anet_error_set(err, ANET_EUSAGE, "bench: --movie takes no other option");
            o->movie = 1;
            return ANET_OK;
        }
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        int rc = ANET_OK;
        if (strcmp(a, "--steps") == 0)
            rc = anet_cli_int_option(a, v, 100, 100000000, &o->steps, err);
        else if (strcmp(a, "--rows") == 0)
            rc = anet_cli_int_option(a, v, 2, 10000, &o->rows, err);
        else if (strcmp(a, "--cols") == 0)
            rc = anet_cli_int_option(a, v, 2, 10000, &o->cols, err);
        else if (strcmp(a, "--threads") == 0)
            rc = anet_cli_int_option(a, v, 1, 256, &o->threads, err);
        else if (strcmp(a, "--method") == 0 && v != NULL)
            o->method = v;
        else
            rc = anet_error_set(err, ANET_EUSAGE, "bench: unknown option '%s'", a);
        if (rc != ANET_OK)
            return rc;
        i++;
    }
    return ANET_OK;
}

/* The default scene made the bench's sheet: rows x cols, uniform activity
 * at phi = 0.2 with telegraph switching, the method, one long force value.
 * As anet_cli_build_sized (*bytes: the simulation's heap). */
static int build_sheet(const options *o, anet_scene **scene, anet_sim **sim, double *bytes,
                       anet_error *err)
{
    char s_rows[64], s_cols[64], s_method[96];
    snprintf(s_rows, sizeof s_rows, "network.rows=%ld", o->rows);
    snprintf(s_cols, sizeof s_cols, "network.cols=%ld", o->cols);
    snprintf(s_method, sizeof s_method, "dynamics.method=\"%s\"", o->method);
    const char *sets[] = {s_rows,
                          s_cols,
                          s_method,
                          "activity.pattern=\"uniform\"",
                          "activity.phi=0.2",
                          "activity.switching=\"telegraph\"",
                          "activity.force=1.0",
                          "dynamics.threads=1",
                          "protocol=({time=1.0e9;})"};
    return anet_cli_build_sized(NULL, sets, (int)(sizeof sets / sizeof *sets), scene, sim, bytes,
                                err);
}

/* The times per step (seconds) of REPS repetitions, sorted by sort_times
 * once all are taken. */
typedef struct {
    double step[REPS];  /* a step of the method */
    double force[REPS]; /* a force evaluation */
    double sw[REPS];    /* a step of telegraph switching */
    double port[REPS];  /* a step of the method with the portable kernel */
    double ref[REPS];   /* a force evaluation by the straightforward bond loop */
    double evals;       /* force evaluations per step of the method */
    long switches;      /* switches in the REPS runs of switching */
} timings;

/* The warm-up (caches, the switching queue), then the method's steps:
 * their times and force evaluations. ANET_OK, or a step's failure with
 * err set. */
static int time_steps(anet_sim *sim, long steps, timings *t, anet_error *err)
{
    if (bench_advance(sim, steps / 10, err) != ANET_OK)
        return err->status;
    long evals0 = anet_stepper_force_evals(sim->stepper);
    int64_t step0 = sim->step;
    for (int r = 0; r < REPS; r++) {
        double t0 = cpu_now();
        int rc = bench_advance(sim, sim->step + steps, err);
        t->step[r] = (cpu_now() - t0) / steps;
        if (rc != ANET_OK)
            return rc;
    }
    t->evals = (double)(anet_stepper_force_evals(sim->stepper) - evals0) / (sim->step - step0);
    return ANET_OK;
}

/* The force evaluation at the sheet's positions (into fx, fy), and the
 * switching sw alone, interleaved. */
static void time_forces(anet_sim *sim, anet_switching *sw, long steps, double *fx, double *fy,
                        timings *t)
{
    t->switches = 0;
    for (int r = 0; r < REPS; r++) {
        double t0 = cpu_now();
        anet_forces_out o = {.fx = fx, .fy = fy};
        for (long k = 0; k < steps; k++)
            anet_forces_eval(anet_stepper_forces(sim->stepper), sim->x, sim->y, sim->fa, &o);
        t->force[r] = (cpu_now() - t0) / steps;
        t0 = cpu_now();
        for (long k = 0; k < steps; k++)
            t->switches += anet_switching_advance(sw, sim->changed);
        t->sw[r] = (cpu_now() - t0) / steps;
    }
}

/* The same step with the portable kernel (port, on the sheet's positions)
 * and the straightforward bond loop (into fx, fy), in the same run: their
 * ratios are what the machine's noise spares. ANET_OK, or a step's failure
 * with err set. */
static int time_kernels(const anet_scene *scene, anet_sim *sim, anet_stepper *port, long steps,
                        double *fx, double *fy, timings *t, anet_error *err)
{
    const anet_lattice *lat = sim->lat;
    for (int r = 0; r < REPS; r++) {
        double t0 = cpu_now();
        int rc = ANET_OK;
        for (long k = 0; k < steps && rc == ANET_OK; k++)
            rc = anet_stepper_apply(port, sim->fa, sim->dt, sim->x, sim->y);
        t->port[r] = (cpu_now() - t0) / steps;
        if (rc != ANET_OK)
            return anet_error_set(err, rc, "bench: %s in a step of '%s' with the portable kernel",
                                  anet_status_message(rc), anet_stepper_type_of(port)->name);
        t0 = cpu_now();
        for (long k = 0; k < steps; k++)
            anet_forces_apply_reference(lat, sim->x, sim->y, sim->fa, scene->activity.cutoff, fx,
                                        fy);
        t->ref[r] = (cpu_now() - t0) / steps;
    }
    return ANET_OK;
}

/* Every timing of the bench on the sheet, sorted, into t: ANET_OK, or the
 * failure (out of memory, a step that failed) with err set. */
static int measure(const anet_scene *scene, anet_sim *sim, long steps, timings *t, anet_error *err)
{
    const anet_lattice *lat = sim->lat;
    double *fx = malloc(lat->n_nodes * sizeof *fx), *fy = malloc(lat->n_nodes * sizeof *fy);
    anet_switching_desc sd = {ANET_SWITCH_TELEGRAPH, sim->n_links, 0.5, 1.0, sim->dt, 99};
    anet_switching *sw = anet_switching_alloc(&sd);
    setenv("ANET_KERNEL", "portable", 1);
    anet_stepper *port =
        anet_stepper_alloc(anet_stepper_type_of(sim->stepper), lat, scene->activity.cutoff, NULL);
    unsetenv("ANET_KERNEL");
    int rc = ANET_OK;
    if (fx == NULL || fy == NULL || sw == NULL || port == NULL) {
        rc = anet_error_set(err, ANET_ENOMEM, "bench: out of memory");
        goto fail;
    }
    if ((rc = time_steps(sim, steps, t, err)) != ANET_OK)
        goto fail;
    time_forces(sim, sw, steps, fx, fy, t);
    if ((rc = time_kernels(scene, sim, port, steps, fx, fy, t, err)) != ANET_OK)
        goto fail;
    sort_times(t->port);
    sort_times(t->ref);
    sort_times(t->step);
    sort_times(t->force);
    sort_times(t->sw);
fail:
    anet_stepper_free(port);
    anet_switching_free(sw);
    free(fx);
    free(fy);
    return rc;
}

/* The sheet, the method and kernel, and the timings as `key: value`
 * lines (docs/benchmarks.md). */
static void print_timings(const options *o, const anet_sim *sim, double bytes, const timings *t)
{
    const anet_lattice *lat = sim->lat;
    const long steps = o->steps;
    printf("sheet: %ld x %ld uniform, phi = %.4g (%d active links), telegraph switching\n", o->rows,
           o->cols, (double)sim->n_links / lat->n_bonds, sim->n_links);
    printf("method: %s\n", anet_stepper_type_of(sim->stepper)->name);
    printf("nodes: %d\nbonds: %d\nslots: %d\n", lat->n_nodes, lat->n_bonds, lat->n_slots);
    printf("kernel: %s\n", anet_forces_kernel(anet_stepper_forces(sim->stepper)));
    anet_cli_print_memory(bytes, lat->n_nodes);
    printf("timing: thread CPU time, best of %d repetitions of %ld steps (median in "
           "brackets)\n",
           REPS, steps);
    printf("us_per_step: %.3f\n", 1e6 * t->step[0]);
    printf("us_per_step_median: %.3f\n", 1e6 * t->step[REPS / 2]);
    printf("steps_per_second: %.0f\n", 1.0 / t->step[0]);
    printf("force_evals_per_step: %.3g\n", t->evals);
    printf("us_per_force_eval: %.3f (%.3f)\n", 1e6 * t->force[0], 1e6 * t->force[REPS / 2]);
    printf("ns_per_slot_eval: %.3f\n", 1e9 * t->force[0] / lat->n_slots);
    printf("us_per_switching_step: %.3f (%.3f)\n", 1e6 * t->sw[0], 1e6 * t->sw[REPS / 2]);
    printf("us_per_step_portable_kernel: %.3f (%.3f)\n", 1e6 * t->port[0], 1e6 * t->port[REPS / 2]);
    printf("us_per_force_eval_bond_loop: %.3f (%.3f)\n", 1e6 * t->ref[0], 1e6 * t->ref[REPS / 2]);
    printf("speedup_step_vs_portable: %.2f\n", t->port[0] / t->step[0]);
    printf("speedup_force_eval_vs_bond_loop: %.2f\n", t->ref[0] / t->force[0]);
    printf("switches_per_step: %.3f\n", (double)t->switches / (REPS * steps));
}

/* ---- anet bench --threads T ------------------------------------------ */

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

/* The memory bandwidth a run of this size gets on 1 and on T threads: a
 * triad a = b + s c over three arrays as large together as the sheet's
 * simulation (so the same level of the memory holds them), split over the
 * team's members in blocks; 32 bytes an element moved (the store's line is
 * read first); each member sweeps its block many times in one team run,
 * so that the team's hand-over is not counted. */
typedef struct {
    double *a, *b, *c;
    size_t n;
    long sweeps; /* each member sweeps its block this often in one team run */
} triad;

static void triad_block(void *ctx, int index, int n)
{
    const triad *t = ctx;
    size_t i0 = t->n * (size_t)index / (size_t)n, i1 = t->n * (size_t)(index + 1) / (size_t)n;
    for (long s = 0; s < t->sweeps; s++)
        for (size_t i = i0; i < i1; i++)
            t->a[i] = t->b[i] + 1.5 * t->c[i] + (double)s;
}

static void nothing(void *ctx, int index, int n)
{
    (void)ctx, (void)index, (void)n;
}

/* The best time (seconds) of one hand-over of a team of `threads`: a run of
 * a function that does nothing, the caller's start to every member's end
 * (each step of a sheet on T threads pays at least one). */
static double bench_handover(int threads)
{
    anet_team *team = anet_team_alloc(threads);
    double best = 1e30;
    for (int r = 0; r < REPS && team != NULL; r++) {
        const long runs = 20000;
        double t0 = wall_now();
        for (long k = 0; k < runs; k++)
            anet_team_run(team, nothing, NULL);
        double dt = (wall_now() - t0) / runs;
        best = dt < best ? dt : best;
    }
    anet_team_free(team);
    return best;
}

/* Best GB/s of REPS alternating repetitions on 1 and on `threads` members
 * into gb[0], gb[1]; ANET_OK or ANET_ENOMEM with err set. */
static int bench_bandwidth(double bytes, int threads, double gb[2], anet_error *err)
{
    triad t = {0};
    t.n = (size_t)(bytes / (3 * sizeof(double))) + 1024;
    t.a = malloc(t.n * sizeof(double));
    t.b = malloc(t.n * sizeof(double));
    t.c = malloc(t.n * sizeof(double));
    anet_team *team[2] = {anet_team_alloc(1), anet_team_alloc(threads)};
    int rc = ANET_OK;
    if (!t.a || !t.b || !t.c || !team[0] || !team[1])
        rc = anet_error_set(err, ANET_ENOMEM, "bench: out of memory for the bandwidth triad");
    else {
        for (size_t i = 0; i < t.n; i++) {
            t.a[i] = 0;
            t.b[i] = (double)i;
            t.c[i] = 1;
        }
        /* at least 2e8 bytes a repetition, so small arrays are timed long enough */
        t.sweeps = (long)(2e8 / (32.0 * t.n)) + 1;
        double best[2] = {1e30, 1e30};
        for (int r = 0; r < REPS; r++)
            for (int k = 0; k < 2; k++) {
                double t0 = wall_now();
                anet_team_run(team[k], triad_block, &t);
                double dt = (wall_now() - t0) / t.sweeps;
                best[k] = dt < best[k] ? dt : best[k];
            }
        for (int k = 0; k < 2; k++)
            gb[k] = 32.0 * t.n / best[k] / 1e9;
    }
    anet_team_free(team[0]);
    anet_team_free(team[1]);
    free(t.a);
    free(t.b);
    free(t.c);
    return rc;
}

/* Wall time per step of the whole step (switching included) on 1 and on
 * T threads, the same sheet switched between the two every repetition so
 * that both see the same machine; then whether two runs from the same
 * start, on 1 and on T threads, end with the same bits. */
static int bench_threads(const options *o, anet_sim *sim, double sim_bytes, anet_error *err)
{
    anet_forces *fw = anet_stepper_forces(sim->stepper);
    double one[REPS], many[REPS], f_one[REPS], f_many[REPS];
    const int n = sim->lat->n_nodes;
    size_t bytes = (size_t)n * sizeof(double);
    double *fx = malloc(bytes), *fy = malloc(bytes);
    if (fx == NULL || fy == NULL) {
        free(fx);
        free(fy);
        return anet_error_set(err, ANET_ENOMEM, "bench: out of memory");
    }
    int rc = ANET_OK;
    for (int r = 0; r < REPS && rc == ANET_OK; r++)
        for (int k = 0; k < 2 && rc == ANET_OK; k++) {
            if (anet_forces_set_threads(fw, k == 0 ? 1 : (int)o->threads) != 0) {
                rc =
                    anet_error_set(err, ANET_ENOMEM, "bench: cannot start %ld threads", o->threads);
                break;
            }
            double t0 = wall_now();
            rc = bench_advance(sim, sim->step + o->steps, err);
            (k == 0 ? one : many)[r] = (wall_now() - t0) / o->steps;
            /* the force evaluation alone (F at the sheet's positions) */
            anet_forces_out fo = {.fx = fx, .fy = fy};
            t0 = wall_now();
            for (long s = 0; s < o->steps; s++)
                anet_forces_eval(fw, sim->x, sim->y, sim->fa, &fo);
            (k == 0 ? f_one : f_many)[r] = (wall_now() - t0) / o->steps;
        }
    free(fx);
    free(fy);
    if (rc != ANET_OK)
        return rc;
    const int used = anet_forces_threads(fw);
    /* the same bits: from one state, o->steps / 10 steps on each count */
    double *x0 = malloc(bytes), *y0 = malloc(bytes), *x1 = malloc(bytes), *y1 = malloc(bytes);
    double *fa = malloc((size_t)sim->lat->n_slots * sizeof(double));
    if (!x0 || !y0 || !x1 || !y1 || !fa)
        rc = anet_error_set(err, ANET_ENOMEM, "bench: out of memory");
    int same = 1;
    if (rc == ANET_OK) {
        memcpy(x0, sim->x, bytes);
        memcpy(y0, sim->y, bytes);
        memcpy(fa, sim->fa, (size_t)sim->lat->n_slots * sizeof(double));
        memcpy(x1, sim->x, bytes);
        memcpy(y1, sim->y, bytes);
        long check = o->steps / 10 > 100 ? o->steps / 10 : 100;
        for (int k = 0; k < 2 && rc == ANET_OK; k++) {
            anet_forces_set_threads(fw, k == 0 ? 1 : (int)o->threads);
            double *x = k == 0 ? x0 : x1, *y = k == 0 ? y0 : y1;
            for (long s = 0; s < check && rc == ANET_OK; s++)
                rc = anet_stepper_apply(sim->stepper, fa, sim->dt, x, y);
        }
        same = memcmp(x0, x1, bytes) == 0 && memcmp(y0, y1, bytes) == 0;
    }
    free(x0);
    free(y0);
    free(x1);
    free(y1);
    free(fa);
    if (rc != ANET_OK)
        return rc == err->status ? rc : anet_error_set(err, rc, "bench: a step failed");
    sort_times(one);
    sort_times(many);
    sort_times(f_one);
    sort_times(f_many);
    printf("threads: %d (timing: wall clock, best of %d alternating repetitions of %ld steps, "
           "median in brackets)\n",
           used, REPS, o->steps);
    printf("us_per_step_1_thread: %.3f (%.3f)\n", 1e6 * one[0], 1e6 * one[REPS / 2]);
    printf("us_per_step_%d_threads: %.3f (%.3f)\n", used, 1e6 * many[0], 1e6 * many[REPS / 2]);
    printf("speedup_threads: %.2f\n", one[0] / many[0]);
    printf("us_per_force_eval_1_thread: %.3f (%.3f)\n", 1e6 * f_one[0], 1e6 * f_one[REPS / 2]);
    printf("us_per_force_eval_%d_threads: %.3f (%.3f)\n", used, 1e6 * f_many[0],
           1e6 * f_many[REPS / 2]);
    printf("speedup_threads_force_eval: %.2f\n", f_one[0] / f_many[0]);
    printf("ns_per_node_step_1_thread: %.3f\n", 1e9 * one[0] / n);
    printf("ns_per_node_step_%d_threads: %.3f\n", used, 1e9 * many[0] / n);
    printf("threads_same_bits: %s\n", same ? "yes" : "NO");
    double gb[2] = {0, 0};
    if ((rc = bench_bandwidth(sim_bytes, used, gb, err)) != ANET_OK)
        return rc;
    printf("memory_GB_per_s_1_thread: %.1f (a triad over %.3g MB, the simulation's size)\n", gb[0],
           sim_bytes / 1e6);
    printf("memory_GB_per_s_%d_threads: %.1f\n", used, gb[1]);
    printf("speedup_threads_memory: %.2f (the ceiling of a step that waits on memory)\n",
           gb[1] / gb[0]);
    printf("us_per_handover_%d_threads: %.3f (a team run that does nothing; a step pays one)\n",
           used, 1e6 * bench_handover(used));
    return same
               ? ANET_OK
               : anet_error_set(err, ANET_ENUMERIC,
                                "bench: %d threads gave other bits than 1 (a bug: forces.c)", used);
}

int anet_cmd_bench(int argc, char **argv)
{
    for (int i = 2; i < argc; i++)
        if (strcmp(argv[i], "--render") == 0)
            return anet_cli_bench_render(argc, argv); /* src/cli/bench_render.c */
    anet_error err;
    anet_error_reset(&err);
    options o;
    if (parse(argc, argv, &o, &err) != ANET_OK)
        return anet_cli_fail(&err);
    if (o.movie)
        return bench_movie();
    anet_scene *scene;
    anet_sim *sim;
    double bytes = 0;
    if (build_sheet(&o, &scene, &sim, &bytes, &err) != ANET_OK)
        return anet_cli_fail(&err);
    timings t;
    int rc = measure(scene, sim, o.steps, &t, &err);
    if (rc == ANET_OK)
        print_timings(&o, sim, bytes, &t);
    if (rc == ANET_OK && o.threads > 0)
        rc = bench_threads(&o, sim, bytes, &err);
    anet_cli_release(scene, sim);
    return rc == ANET_OK ? 0 : anet_cli_fail(&err);
}
