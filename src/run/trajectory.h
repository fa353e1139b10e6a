/* outputs.trajectory: frames of the whole sheet for other tools, as an
 * observer of the simulation. Private to run/.
 *
 * Extended XYZ (ASE's and OVITO's reader): a block per frame, its first
 * line the number of nodes, its second the properties of each node line
 * (species "X", pos x y 0 with 17 digits, so every double reads back
 * exactly, active 0/1, with `stress` sigma_mean and sxx, syy, sxy) and the frame's values: Time,
 * step, force, rg, energy, n_on, pbc "F F F" and links_on, a string of one character per active
 * link in the order of the bonds file ("+" ON, "-" OFF). The network goes once to <stem>_bonds.csv
 * beside it: bond,a,b,active,link for every bond kept (bond: as in the state's links file; link:
 * the index into links_on, -1 for a passive bond). Each frame is written whole (io/csv.h).
 */
#ifndef ANET_RUN_TRAJECTORY_H
#define ANET_RUN_TRAJECTORY_H

#include <stddef.h>

#include "core/blob.h"
#include "core/error.h"
#include "io/h5md.h"
#include "scene/scene.h"
#include "sim/sim.h"

typedef struct run_trajectory run_trajectory;

/* The bonds file beside the trajectory at path: <stem>_bonds.csv. */
void run_trajectory_bonds_path(const char *path, char *out, size_t cap);

/* The network as an H5MD trajectory describes it (io/h5md.h): its bonds
 * kept and its active links, in the order of the link states. */
typedef struct {
    anet_h5md_desc d;
    int *ba, *bb, *la, *lb;
    char *text;
} run_h5md_layout;

/* Fills l for the scene's network (stress: the frames carry it). ANET_OK
 * or ANET_ENOMEM; run_h5md_layout_free frees it (either way). */
int run_h5md_layout_make(run_h5md_layout *l, const anet_scene *scene, const anet_sim *sim,
                         int stress, anet_error *err);
void run_h5md_layout_free(run_h5md_layout *l);

/* Opens the scene's trajectory under dir, fresh (r NULL: the bonds file
 * written too) or resumed from the checkpoint's section r (ck_name for
 * messages): the file cut back to the frames it counts. Sets *out even on
 * failure (close it) and *obs to its observer. ANET_OK or the failure. */
int run_trajectory_open(run_trajectory **out, const anet_scene *scene, const anet_sim *sim,
                        const char *dir, anet_blob_in *r, const char *ck_name, anet_observer *obs,
                        anet_error *err);

/* At a checkpoint: the frames so far on the disk and the section "TRAJ"
 * (its place) into b. */
int run_trajectory_checkpoint(run_trajectory *t, anet_blob *b, anet_error *err);

/* Closes and frees; NULL is a no-op. */
int run_trajectory_close(run_trajectory *t, anet_error *err);

#endif
