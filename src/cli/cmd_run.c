#include <stdio.h>

#include "cli/cli.h"
#include "run/images.h"
#include "run/run.h"
#include "sim/sim.h"

int anet_cmd_run(int argc, char **argv)
{
    anet_error err;
    anet_error_reset(&err);
    anet_cli_scene_opts o;
    if (anet_cli_parse_scene_opts(argc - 2, argv + 2, 1, &o, &err) != ANET_OK)
        return anet_cli_fail(&err);
    anet_scene *scene;
    anet_sim *sim;
    if (anet_cli_build(o.scene_path, o.sets, o.n_sets, &scene, &sim, &err) != ANET_OK)
        return anet_cli_fail(&err);
    anet_cli_progress prog;
    anet_cli_progress_init(&prog, o.quiet);
    anet_run_desc desc = {o.outdir, anet_cli_command_line(argc, argv), anet_cli_progress_update,
                          &prog};
    char note[256];
    if (!o.quiet && anet_images_movie_note(scene, note, sizeof note))
        fprintf(stderr, "anet: note: %s\n", note);
    double t0 = anet_cli_now();
    int rc = anet_run_scene(scene, sim, &desc, &err);
    double wall = anet_cli_now() - t0;
    if (rc == ANET_OK && !o.quiet)
        fprintf(stderr, "anet: %lld steps (t = %g) in %.2f s, %.3g us/step; outputs in %s\n",
                (long long)sim->total_steps, sim->total_steps * sim->dt, wall,
                sim->total_steps > 0 ? 1e6 * wall / sim->total_steps : 0.0, o.outdir);
    anet_cli_release(scene, sim);
    return rc == ANET_OK ? 0 : anet_cli_fail(&err);
}
