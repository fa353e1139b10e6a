/* anet bench --render: a frame of a big sheet drawn link by link against
 * the links' level of detail (the sheet's triangles, render/lod.h), timed
 * in one run (docs/benchmarks.md "Big sheets: the links' level of detail").
 *
 *   anet bench --render [--rows R] [--cols C] [--frames N] [--steps S] [--out DIR]
 *
 * The default scene's sheet made R x C (default 1000 x 1000: Mov1's active
 * core, f = 3), S steps simulated first (default 200, t = 2: the core
 * pulling), then MOVIE_REPS repetitions, interleaved, of N frames (default
 * 5) each way, of the movie's 1280 x 720 frame of the undeformed sheet's
 * view with its margin, at the movie's "auto" samples for links (1) and
 * the default link width: links (every link, as lod = "links"), fine (the
 * sheet's triangles, their colours from the links, anet_lod_face_colors,
 * then the draw) and, where the view's scale gives the level of detail a
 * step k > 1 (anet_lod_step), faces: the coarse mesh of step k, its colours
 * from the fine ones (as lod = "faces" draws). Prints the frames per second
 * (wall clock, best repetition and median), the CPU time per frame of the
 * process (and of the colours alone), the ratios, the scale and what lod = "auto" picks there, and
 * the frames compared with the links' (anet_compare_images at its defaults and the mean colours of
 * a 16 x 16 grid of blocks); --out DIR writes them as links.png, fine.png and faces.png. The
 * drawing only: no text, legend or encoder.
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli/cli.h"
#include "compare/compare.h"
#include "io/png.h"
#include "render/lod.h"
#include "render/render.h"
#include "run/images.h"
#include "sim/lattice.h"
#include "sim/sim.h"

#define RENDER_REPS 3
#define RENDER_W    1280
#define RENDER_H    720

typedef struct {
    long rows, cols, frames, steps;
    const char *out;
} render_opts;

static int parse(int argc, char **argv, render_opts *o, anet_error *err)
{
    *o = (render_opts){1000, 1000, 5, 200, NULL};
    for (int i = 2; i < argc; i++) {
        const char *a = argv[i], *v = i + 1 < argc ? argv[i + 1] : NULL;
        int rc = ANET_OK;
        if (strcmp(a, "--render") == 0)
            continue;
        if (strcmp(a, "--rows") == 0)
            rc = anet_cli_int_option(a, v, 2, 10000, &o->rows, err);
        else if (strcmp(a, "--cols") == 0)
            rc = anet_cli_int_option(a, v, 2, 10000, &o->cols, err);
        else if (strcmp(a, "--frames") == 0)
            rc = anet_cli_int_option(a, v, 1, 100000, &o->frames, err);
        else if (strcmp(a, "--steps") == 0)
            rc = anet_cli_int_option(a, v, 0, 100000000, &o->steps, err);
        else if (strcmp(a, "--out") == 0 && v != NULL)
            o->out = v;
        else
            rc = anet_error_set(err, ANET_EUSAGE,
                                "bench --render: unknown option '%s' (takes --rows, --cols, "
                                "--frames, --steps, --out)",
                                a);
        if (rc != ANET_OK)
            return rc;
        i++;
    }
    return ANET_OK;
}

static double process_cpu(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
}

typedef struct {
    anet_scene *scene;
    anet_sim *sim;
    anet_renderer *r;
    anet_render_desc rd;
    int n_links, n_faces;
    int *a, *b, *faces, *face_links;
    unsigned char *cat, *face_rgba, *img[3]; /* links, fine, faces */
    anet_lod_coarse *coarse;                 /* step k > 1, or NULL */
    double px_per_b;
    int k;
} bench;

static void bench_free(bench *bn)
{
    anet_renderer_free(bn->r);
    free(bn->a);
    free(bn->b);
    free(bn->faces);
    free(bn->face_links);
    free(bn->cat);
    free(bn->face_rgba);
    for (int w = 0; w < 3; w++)
        free(bn->img[w]);
    anet_lod_coarse_free(bn->coarse);
    anet_cli_release(bn->scene, bn->sim);
}

/* The sheet warmed up, its links with their categories now, its triangles
 * and their links, the renderer of the movie's view. */
static int setup(bench *bn, const render_opts *o, anet_error *err)
{
    char rows[64], cols[64];
    snprintf(rows, sizeof rows, "network.rows=%ld", o->rows);
    snprintf(cols, sizeof cols, "network.cols=%ld", o->cols);
    const char *sets[] = {rows, cols};
    if (anet_cli_build(NULL, sets, 2, &bn->scene, &bn->sim, err) != ANET_OK)
        return err->status;
    anet_sim *sim = bn->sim;
    int rc = anet_sim_advance(sim, o->steps);
    if (rc != ANET_OK)
        return anet_error_set(err, rc, "bench --render: %s in the first %ld steps",
                              anet_status_message(rc), o->steps);
    const anet_lattice *lat = sim->lat;
    size_t m = (size_t)(lat->n_bonds > 0 ? lat->n_bonds : 1), pix = (size_t)RENDER_W * RENDER_H;
    bn->a = malloc(m * sizeof *bn->a);
    bn->b = malloc(m * sizeof *bn->b);
    bn->cat = malloc(m);
    for (int w = 0; w < 3; w++)
        bn->img[w] = malloc(4 * pix);
    if (!bn->a || !bn->b || !bn->cat || !bn->img[0] || !bn->img[1] || !bn->img[2])
        return anet_error_set(err, ANET_ENOMEM, "bench --render: out of memory");
    const unsigned char *on = anet_switching_states(sim->sw);
    for (int sl = 0, link = 0; sl < lat->n_slots; sl++) {
        if (!lat->slot_kept[sl])
            continue;
        bn->a[bn->n_links] = lat->slot_a[sl];
        bn->b[bn->n_links] = lat->slot_b[sl];
        bn->cat[bn->n_links] = !sim->slot_active[sl] ? ANET_LINK_PASSIVE
                               : on[link++]          ? ANET_LINK_ACTIVE_ON
                                                     : ANET_LINK_ACTIVE_OFF;
        bn->n_links++;
    }
    if ((bn->n_faces = anet_lattice_faces(lat, &bn->faces, err)) < 0)
        return err->status;
    if ((rc = anet_lod_face_links(lat->n_nodes, bn->n_links, bn->a, bn->b, bn->n_faces, bn->faces,
                                  &bn->face_links, err)) != ANET_OK)
        return rc;
    if ((bn->face_rgba = malloc(4 * (size_t)(bn->n_faces > 0 ? bn->n_faces : 1))) == NULL)
        return anet_error_set(err, ANET_ENOMEM, "bench --render: out of memory");

    /* the movie's view: the undeformed sheet's box, the margin of 5% of
     * its larger side on every side; one sample, the default link width */
    anet_render_desc *rd = &bn->rd;
    rd->width = RENDER_W;
    rd->height = RENDER_H;
    rd->samples = 1;
    rd->link_width = 2.0f;
    static const anet_scene_picture no_colors; /* the scene's default colours */
    anet_images_colors(&no_colors, rd);
    double x0 = lat->x0[0], x1 = x0, y0 = lat->y0[0], y1 = y0;
    for (int i = 1; i < lat->n_nodes; i++) {
        x0 = fmin(x0, lat->x0[i]);
        x1 = fmax(x1, lat->x0[i]);
        y0 = fmin(y0, lat->y0[i]);
        y1 = fmax(y1, lat->y0[i]);
    }
    double pad = 0.05 * fmax(fmax(x1 - x0, y1 - y0), 1.0);
    rd->view[0] = x0 - pad;
    rd->view[1] = x1 + pad;
    rd->view[2] = y0 - pad;
    rd->view[3] = y1 + pad;
    bn->px_per_b =
        fmin(RENDER_W / (rd->view[1] - rd->view[0]), RENDER_H / (rd->view[3] - rd->view[2]));
    if ((bn->r = anet_renderer_alloc(rd, err)) == NULL)
        return err->status;
    bn->k = anet_lod_step(bn->px_per_b, rd->link_width);
    if (bn->k > 1) {
        bn->coarse =
            anet_lod_coarse_alloc(lat->rows, lat->cols, bn->k, bn->n_faces, bn->faces, err);
        if (bn->coarse == NULL)
            return err->status;
    }
    return ANET_OK;
}

/* One frame drawn one way into img: every link (way 0), or the
 * triangles' colours made from the links and drawn (1), or those of the
 * coarse mesh from them (2). */
static int frame(bench *bn, int way, unsigned char *img, anet_error *err)
{
    const anet_sim *sim = bn->sim;
    anet_draw_list dl = {0};
    dl.n_nodes = sim->lat->n_nodes;
    dl.x = sim->x;
    dl.y = sim->y;
    dl.category = bn->cat;
    if (way == 0) {
        dl.n_links = bn->n_links;
        dl.a = bn->a;
        dl.b = bn->b;
    } else {
        dl.n_faces = bn->n_faces;
        dl.faces = bn->faces;
        anet_lod_face_colors(&dl, bn->face_links, &bn->rd, bn->px_per_b, bn->face_rgba);
        dl.face_rgba = bn->face_rgba;
        dl.face_overlap_shade = ANET_LOD_OVERLAP_SHADE;
    }
    if (way == 2) {
        if ((dl.n_faces = anet_lod_coarse_mesh(bn->coarse, &dl, bn->face_rgba, err)) < 0)
            return err->status;
        dl.faces = bn->coarse->faces;
        dl.face_rgba = bn->coarse->rgba;
    }
    return anet_renderer_draw(bn->r, &dl, img, err);
}

static int by_value(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static int write_frame(const char *dir, const char *name, const unsigned char *img, anet_error *err)
{
    char path[1100];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    anet_png_text text[1] = {{"Software", "anet " ANET_VERSION " bench --render"}};
    return anet_png_write(path, img, RENDER_W, RENDER_H, 4 * RENDER_W, 4, text, 1, err);
}

int anet_cli_bench_render(int argc, char **argv)
{
    anet_error err;
    anet_error_reset(&err);
    render_opts o;
    if (parse(argc, argv, &o, &err) != ANET_OK)
        return anet_cli_fail(&err);
    if (o.out != NULL && mkdir(o.out, 0777) != 0 && access(o.out, W_OK) != 0) {
        anet_error_set(&err, ANET_EIO, "bench --render: --out %s: cannot make or write it", o.out);
        return anet_cli_fail(&err);
    }
    bench bn = {0};
    double t_setup = anet_cli_now();
    int rc = setup(&bn, &o, &err);
    t_setup = anet_cli_now() - t_setup;
    int ways = bn.k > 1 ? 3 : 2;
    static const char *const names[3] = {"links", "fine", "faces"};
    /* a first frame each way outside the clocks (buffers sized, shaders
     * compiled) */
    for (int way = 0; way < ways && rc == ANET_OK; way++)
        rc = frame(&bn, way, bn.img[way], &err);
    double t[3][RENDER_REPS], cpu[3][RENDER_REPS];
    for (int rep = 0; rep < RENDER_REPS && rc == ANET_OK; rep++)
        for (int way = 0; way < ways && rc == ANET_OK; way++) {
            double c0 = process_cpu(), t0 = anet_cli_now();
            for (long k = 0; k < o.frames && rc == ANET_OK; k++)
                rc = frame(&bn, way, bn.img[way], &err);
            t[way][rep] = anet_cli_now() - t0;
            cpu[way][rep] = process_cpu() - c0;
        }
    /* the colours alone, the CPU part of a frame of triangles */
    double t_colors = process_cpu(), t_coarse = 0.0;
    if (rc == ANET_OK) {
        anet_draw_list dl = {0};
        dl.n_nodes = bn.sim->lat->n_nodes;
        dl.x = bn.sim->x;
        dl.y = bn.sim->y;
        dl.category = bn.cat;
        dl.n_faces = bn.n_faces;
        dl.faces = bn.faces;
        for (long k = 0; k < o.frames; k++)
            anet_lod_face_colors(&dl, bn.face_links, &bn.rd, bn.px_per_b, bn.face_rgba);
        t_colors = (process_cpu() - t_colors) / o.frames;
        t_coarse = process_cpu();
        for (long k = 0; bn.coarse != NULL && k < o.frames; k++)
            if (anet_lod_coarse_mesh(bn.coarse, &dl, bn.face_rgba, &err) < 0)
                rc = err.status;
        t_coarse = (process_cpu() - t_coarse) / o.frames;
    }
    anet_compare_result cr[3];
    anet_compare_blocks_result br[3];
    for (int way = 1; way < ways && rc == ANET_OK; way++) {
        rc = anet_compare_images(bn.img[0], bn.img[way], RENDER_W, RENDER_H, NULL, &cr[way], NULL,
                                 &err);
        if (rc == ANET_OK)
            rc = anet_compare_blocks(bn.img[0], bn.img[way], RENDER_W, RENDER_H, 16, 16, &br[way],
                                     &err);
    }
    for (int way = 0; way < ways && rc == ANET_OK && o.out != NULL; way++) {
        char name[32];
        snprintf(name, sizeof name, "%s.png", names[way]);
        rc = write_frame(o.out, name, bn.img[way], &err);
    }
    if (rc != ANET_OK) {
        bench_free(&bn);
        return anet_cli_fail(&err);
    }
    double best[3], median[3], cpu_best[3];
    for (int way = 0; way < ways; way++) {
        int b = 0;
        for (int rep = 1; rep < RENDER_REPS; rep++)
            b = t[way][rep] < t[way][b] ? rep : b;
        cpu_best[way] = cpu[way][b];
        qsort(t[way], RENDER_REPS, sizeof(double), by_value);
        best[way] = o.frames / t[way][0];
        median[way] = o.frames / t[way][RENDER_REPS / 2];
    }
    const anet_lattice *lat = bn.sim->lat;
    double thr = anet_lod_threshold(bn.rd.link_width);
    printf("render: %d x %d, samples %d, link width %g px, the movie's view of the undeformed "
           "sheet\n",
           RENDER_W, RENDER_H, bn.rd.samples, bn.rd.link_width);
    printf("sheet: %ld x %ld, the default scene's (%s): %d nodes, %d links, %d triangles, after "
           "%ld steps (t = %g)\n",
           o.rows, o.cols, bn.scene->description, lat->n_nodes, bn.n_links, bn.n_faces, o.steps,
           bn.sim->step * bn.sim->dt);
    printf("renderer: %s\n", anet_renderer_info(bn.r));
    printf("cpus: %ld\n", sysconf(_SC_NPROCESSORS_ONLN));
    printf("setup_s: %.1f (the sheet built and simulated)\n", t_setup);
    printf("scale_px_per_b: %.3f; lod threshold %.3f: auto draws %s; step %d", bn.px_per_b, thr,
           bn.px_per_b <= thr ? "faces" : "links", bn.k);
    if (bn.coarse != NULL)
        printf(" (%d triangles drawn, %d of %d cells by their fine triangles)", bn.coarse->n_faces,
               bn.coarse->n_folded, bn.coarse->n_cells);
    printf("\n");
    printf("timing: wall clock, best of %d repetitions of %ld frames each way, interleaved "
           "(median in brackets)\n",
           RENDER_REPS, o.frames);
    for (int way = 0; way < ways; way++)
        printf("%s_fps: %.2f (%.2f)\n", names[way], best[way], median[way]);
    /* what lod = "auto" draws here: the links, or the triangles (the coarse
     * mesh where there is one) */
    int autow = bn.px_per_b > thr ? 0 : ways - 1;
    printf("auto_fps: %.2f (%.2f) (lod = \"auto\" draws %s here)\n", best[autow], median[autow],
           names[autow]);
    for (int way = 1; way < ways; way++)
        printf("%s_over_links: %.1f\n", names[way], best[way] / best[0]);
    printf("cpu_ms_per_frame:");
    for (int way = 0; way < ways; way++)
        printf(" %.1f %s%s", 1e3 * cpu_best[way] / o.frames, names[way],
               way + 1 < ways ? "," : " (all threads)\n");
    printf("colors_cpu_ms: %.1f triangles' colours from the links, %.1f the coarse mesh from "
           "them (parts of those frames)\n",
           1e3 * t_colors, 1e3 * t_coarse);
    for (int way = 1; way < ways; way++) {
        printf("compare_%s: %ld of %ld pixels differ from links' (anet compare's defaults: "
               "%.2f%%), %ld anti-aliasing; RMSE %.2f, PSNR %.1f dB\n",
               names[way], cr[way].n_diff, cr[way].n_pixels, 100.0 * cr[way].diff_fraction,
               cr[way].n_aa, cr[way].rmse, cr[way].psnr);
        printf("blocks_%s: 16 x 16 blocks' mean colours differ from links' by at most %.1f "
               "(block %d, %d), %.2f on average (of 255)\n",
               names[way], br[way].max, br[way].worst_i, br[way].worst_j, br[way].mean);
    }
    if (o.out != NULL)
        printf("frames: %s/{links,fine%s}.png\n", o.out, ways > 2 ? ",faces" : "");
    bench_free(&bn);
    return 0;
}
