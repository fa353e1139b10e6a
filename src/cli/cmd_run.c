#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli/cli.h"
#include "compare/golden.h"
#include "run/images.h"
#include "run/run.h"
#include "sim/sim.h"

/* The image outputs of a scene (snapshots, then heat maps): the file each
 * names, i from 0; NULL past the last. */
static const char *image_file(const anet_scene *scene, int i)
{
    if (i < scene->n_snapshots)
        return scene->snapshots[i].file;
    i -= scene->n_snapshots;
    return i < scene->n_heatmaps ? scene->heatmaps[i].file : NULL;
}

/* Where an output file goes (as src/run does) and where its golden lives:
 * DIR/<file>, or DIR/<basename> for an absolute file. */
static void image_paths(const char *outdir, const char *golden_dir, const char *file, char *out,
                        char *gold, char *diff, size_t n)
{
    if (file[0] == '/')
        snprintf(out, n, "%s", file);
    else
        snprintf(out, n, "%s/%s", outdir, file);
    const char *base = strrchr(file, '/');
    snprintf(gold, n, "%s/%s", golden_dir, file[0] == '/' ? base + 1 : file);
    size_t len = strlen(out);
    if (len > 4 && strcmp(out + len - 4, ".png") == 0)
        snprintf(diff, n, "%.*s.diff.png", (int)(len - 4), out);
    else
        snprintf(diff, n, "%s.diff.png", out);
}

/* --update-golden: the outputs copied into the golden directory. */
static int update_golden(const anet_scene *scene, const anet_cli_scene_opts *o, anet_error *err)
{
    char out[2200], gold[2200], diff[2200];
    const char *file;
    for (int i = 0; (file = image_file(scene, i)) != NULL; i++) {
        image_paths(o->outdir, o->compare_to, file, out, gold, diff, sizeof out);
        int rc = anet_golden_copy(out, gold, err);
        if (rc != ANET_OK)
            return rc;
        printf("golden: wrote %s\n", gold);
    }
    return ANET_OK;
}

/* --compare-to: every image output against its golden; a table on stdout,
 * diff images beside the outputs, the HTML report in OUT/compare-report.
 * *differs is set when any is not within the tolerance. */
static int compare_golden(const anet_scene *scene, const anet_cli_scene_opts *o, int *differs,
                          anet_error *err)
{
    int n = scene->n_snapshots + scene->n_heatmaps, rc = ANET_OK;
    anet_golden_row *rows = calloc((size_t)(n > 0 ? n : 1), sizeof *rows);
    char(*paths)[3][2200] = calloc((size_t)(n > 0 ? n : 1), sizeof *paths);
    if (rows == NULL || paths == NULL) {
        free(rows);
        free(paths);
        return anet_error_set(err, ANET_ENOMEM, "no memory for the comparison");
    }
    const anet_tolerance *t = &o->tol;
    char how[160];
    anet_compare_describe(&t->cmp, how, sizeof how);
    printf("golden images in %s (%s; at most %ld differing pixels and %.3g of the pixels, PSNR at "
           "least %.1f dB):\n",
           o->compare_to, how, t->max_diff_pixels, t->max_diff_fraction, t->min_psnr);
    printf("  %-28s %-10s %9s %10s %5s %8s\n", "image", "status", "diff_px", "fraction", "max",
           "psnr_db");
    *differs = 0;
    for (int i = 0; i < n && rc == ANET_OK; i++) {
        char *out = paths[i][0], *gold = paths[i][1], *diff = paths[i][2];
        image_paths(o->outdir, o->compare_to, image_file(scene, i), out, gold, diff, 2200);
        anet_golden_row *r = &rows[i];
        r->name = image_file(scene, i);
        r->expected = gold;
        r->actual = out;
        rc = anet_golden_compare_files(gold, out, t, diff, 1, &r->item, err);
        if (rc != ANET_OK)
            break;
        r->diff = r->item.status == ANET_GOLDEN_SAME || r->item.status == ANET_GOLDEN_DIFFERENT
                      ? diff
                      : NULL;
        const anet_compare_result *m = &r->item.res;
        if (r->diff != NULL) {
            char psnr[32];
            snprintf(psnr, sizeof psnr, isinf(m->psnr) ? "inf" : "%.2f", m->psnr);
            printf("  %-28s %-10s %9ld %10.3g %5d %8s", r->name,
                   anet_golden_status_name(r->item.status), m->n_diff, m->diff_fraction,
                   m->max_channel_diff, psnr);
        } else
            printf("  %-28s %-10s %9s %10s %5s %8s", r->name,
                   anet_golden_status_name(r->item.status), "-", "-", "-", "-");
        if (r->item.status != ANET_GOLDEN_SAME) {
            printf("  (%s)", r->item.why);
            *differs = 1;
        }
        printf("\n");
    }
    if (rc == ANET_OK) {
        char dir[2200];
        snprintf(dir, sizeof dir, "%s/compare-report", o->outdir);
        rc = anet_golden_report(dir, "anet golden-image comparison", rows, n, t, err);
        if (rc == ANET_OK)
            printf("report: %s/index.html\n", dir);
        if (*differs)
            printf("result: DIFFERENT: images differ from their goldens or have none; if the "
                   "change is intended, run again with --update-golden to accept it\n");
        else
            printf("result: every image within the tolerance\n");
    }
    free(rows);
    free(paths);
    return rc;
}

/* The warning for bounded chatter seen during the run (sim.h, chatter_*). */
static void chatter_warning(const anet_sim *sim)
{
    if (sim->chatter_t < 0.0 && sim->chatter_rises == 0)
        return;
    double f = 0.0;
    for (int k = 0; k < sim->n_segments; k++)
        f = fmax(f, fabs(sim->segments[k].force));
    const anet_stepper_type *t = anet_stepper_type_of(sim->stepper);
    fprintf(stderr, "anet: warning: bounded chatter:");
    if (sim->chatter_t >= 0.0)
        fprintf(stderr,
                " from t = %g (step %lld), up to %d ON active links at once were stiffer than "
                "'%s' can follow at dt = %g (2 f max(s(L)/L, s'(L)) dt > %g; with the bare law "
                "the ON bonds shorter than about f dt); each flips direction every step with an "
                "amplitude of about f dt = %.3g b.",
                sim->chatter_t, (long long)sim->chatter_step, sim->chatter_max, t->name, sim->dt,
                t->stability, f * sim->dt);
    if (sim->chatter_rises > 0)
        fprintf(stderr,
                " %s frozen-state energy rose over checked steps (at %d check%s) while the "
                "spring network stayed within its limit (c / lambda >= %.4g > dt), so the run "
                "went on.",
                sim->chatter_t >= 0.0 ? "The" : "the", sim->chatter_rises,
                sim->chatter_rises == 1 ? "" : "s", sim->chatter_springs_dt);
    fprintf(stderr, " This is the study's own recipe at high force (docs/methods.md, \"Chatter "
                    "is not blow-up\"); for a smooth trajectory use dynamics.method = \"rkc\" "
                    "(`anet info` gives its stages once folded; outputs.observables.chatter "
                    "counts the links per row)\n");
}

int anet_cmd_run(int argc, char **argv)
{
    anet_error err;
    anet_error_reset(&err);
    anet_cli_scene_opts o;
    if (anet_cli_parse_scene_opts(argc - 2, argv + 2, 1, &o, &err) != ANET_OK)
        return anet_cli_fail(&err);
    anet_scene *scene;
    anet_sim *sim;
    if (o.deterministic)
        anet_cli_deterministic_env();
    /* --resume DIR without a scene: the one the run began with */
    char resolved[1200];
    const char *scene_path = o.scene_path;
    if (o.resume != NULL && scene_path == NULL) {
        /* --threads changes how, not what: it may come with the run's own scene */
        const int only_threads = o.n_sets == 1 && o.sets[0] == o.threads_set;
        if (o.n_sets > 0 && !only_threads) {
            anet_error_set(&err, ANET_EUSAGE,
                           "--resume %s: --set needs the scene it applies to (the run's own "
                           "resolved.scene already holds its settings)",
                           o.resume);
            return anet_cli_fail(&err);
        }
        snprintf(resolved, sizeof resolved, "%s/resolved.scene", o.resume);
        scene_path = resolved;
    }
    if (anet_cli_build(scene_path, o.sets, o.n_sets, &scene, &sim, &err) != ANET_OK)
        return anet_cli_fail(&err);
    anet_cli_progress prog;
    anet_cli_progress_init(&prog, o.quiet);
    anet_cli_catch_signals();
    int64_t resumed_at = -1;
    double images_seconds = 0.0;
    anet_run_desc desc = {o.outdir,
                          anet_cli_command_line(argc, argv),
                          anet_cli_progress_update,
                          &prog,
                          o.gl,
                          o.resume != NULL,
                          o.restart,
                          &resumed_at,
                          &images_seconds};
    char note[600];
    if (anet_cli_stage_warning(&o, sim, note, sizeof note))
        fprintf(stderr, "anet: warning: %s\n", note);
    if (!o.quiet && anet_images_movie_note(scene, note, sizeof note))
        fprintf(stderr, "anet: note: %s\n", note);
    if (!o.quiet && sim->auto_reason[0] != '\0')
        fprintf(stderr, "anet: note: dynamics.method = \"auto\" picked %s at dt = %g: %s\n",
                anet_stepper_type_of(sim->stepper)->name, sim->dt, sim->auto_reason);
    double t0 = anet_cli_now();
    int rc = anet_run_scene(scene, sim, &desc, &err);
    double wall = anet_cli_now() - t0;
    if (o.resume != NULL && !o.quiet && (rc == ANET_OK || rc == ANET_EINTR))
        fprintf(stderr,
                resumed_at >= 0 ? "anet: resumed %s at its checkpoint, t = %g (step %lld)\n"
                                : "anet: %s had no checkpoint yet: ran from the start\n",
                o.resume, resumed_at * sim->dt, (long long)resumed_at);
    chatter_warning(sim);
    if (rc == ANET_OK && !o.quiet) {
        const int64_t from = resumed_at > 0 ? resumed_at : 0, ran = sim->total_steps - from;
        char span[64];
        if (from > 0)
            snprintf(span, sizeof span, "t = %g to %g", from * sim->dt, sim->total_steps * sim->dt);
        else
            snprintf(span, sizeof span, "t = %g", sim->total_steps * sim->dt);
        char pics[160] = "";
        if (images_seconds > 0.0) /* what the pictures took, and what is left for the physics */
            snprintf(pics, sizeof pics,
                     " (of which the pictures, drawn, encoded and written, %.2f s; the rest, "
                     "simulating and the other outputs, %.3g us/step)",
                     images_seconds, ran > 0 ? 1e6 * fmax(wall - images_seconds, 0.0) / ran : 0.0);
        fprintf(stderr, "anet: %lld steps (%s) in %.2f s, %.3g us/step%s; outputs in %s\n",
                (long long)ran, span, wall, ran > 0 ? 1e6 * wall / ran : 0.0, pics, o.outdir);
    }
    int differs = 0;
    if (rc == ANET_OK && o.compare_to != NULL)
        rc = o.update_golden ? update_golden(scene, &o, &err)
                             : compare_golden(scene, &o, &differs, &err);
    const int ck_on = scene->outputs.checkpoint.enabled;
    anet_cli_release(scene, sim);
    if (rc == ANET_EINTR) {
        const int sig = anet_cli_stop_signal();
        fprintf(stderr,
                "anet: %s by signal %d (%s): the outputs in %s are whole files: the CSVs end on "
                "whole rows, summary.csv has the force value it stopped in marked partial, the "
                "movie plays up to the stop; %s%s%s\n",
                err.text, sig, strsignal(sig), o.outdir,
                ck_on ? "go on with: anet run --resume "
                      : "outputs.checkpoint is off: run the same "
                        "command again to start over",
                ck_on ? o.outdir : "", ck_on ? " (or start over with --restart)" : "");
        return 128 + sig;
    }
    if (rc != ANET_OK)
        return anet_cli_fail(&err);
    return differs ? 1 : 0;
}
