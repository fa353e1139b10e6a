/* anet render: a run's pictures drawn again from its trajectory. */
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli/cli.h"
#include "run/rerender.h"

int anet_cmd_render(int argc, char **argv)
{
    anet_error err;
    anet_error_reset(&err);
    if (argc < 3 || argv[2][0] == '-') {
        anet_error_set(&err, ANET_EUSAGE,
                       "render needs the trajectory: anet render TRAJ [SCENE] [-o DIR] ...");
        return anet_cli_fail(&err);
    }
    const char *traj = argv[2];
    anet_cli_scene_opts o;
    if (anet_cli_parse_scene_opts(argc - 3, argv + 3, 1, &o, &err) != ANET_OK)
        return anet_cli_fail(&err);
    if (o.compare_to != NULL || o.resume != NULL || o.restart) {
        anet_error_set(&err, ANET_EUSAGE,
                       "render takes no %s (compare its pictures with `anet compare`)",
                       o.compare_to != NULL ? "--compare-to"
                       : o.resume           ? "--resume"
                                            : "--restart");
        return anet_cli_fail(&err);
    }
    /* without SCENE: the run's own, beside its trajectory */
    char resolved[1200];
    const char *scene_path = o.scene_path;
    if (scene_path == NULL) {
        const char *slash = strrchr(traj, '/');
        snprintf(resolved, sizeof resolved, "%.*s%sresolved.scene", slash ? (int)(slash - traj) : 0,
                 traj, slash ? "/" : "");
        if (access(resolved, R_OK) != 0) {
            anet_error_set(&err, ANET_EUSAGE,
                           "render: no SCENE given and no %s beside the trajectory: give the "
                           "scene the run was made from",
                           resolved);
            return anet_cli_fail(&err);
        }
        scene_path = resolved;
    }
    if (o.deterministic)
        anet_cli_deterministic_env();
    anet_scene *scene;
    anet_sim *sim;
    if (anet_cli_build(scene_path, o.sets, o.n_sets, &scene, &sim, &err) != ANET_OK)
        return anet_cli_fail(&err);
    anet_rerender_desc d = {.trajectory = traj, .outdir = o.outdir, .gl_backend = o.gl};
    double t0 = anet_cli_now();
    int rc = anet_rerender(scene, sim, &d, &err);
    double wall = anet_cli_now() - t0;
    if (rc == ANET_OK && !o.quiet) {
        if (d.inexact > 0)
            fprintf(stderr,
                    "anet: note: %d picture time%s fell between the trajectory's frames: each "
                    "took the nearest frame, at most %g time units away\n",
                    d.inexact, d.inexact == 1 ? "" : "s", d.worst_gap);
        fprintf(stderr, "anet: drew from %d frames of %s in %.2f s; outputs in %s\n", d.frames_read,
                traj, wall, o.outdir);
    }
    anet_cli_release(scene, sim);
    return rc == ANET_OK ? 0 : anet_cli_fail(&err);
}
