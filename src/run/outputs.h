/* The run's CSV outputs (observables, summary, state) as observers of the
 * simulation, opened fresh or resumed from a checkpoint. Private to run/. */
#ifndef ANET_RUN_OUTPUTS_H
#define ANET_RUN_OUTPUTS_H

#include <stddef.h>

#include "core/blob.h"
#include "core/error.h"
#include "scene/scene.h"
#include "sim/sim.h"

typedef struct run_outputs run_outputs;

/* Opens the CSVs and the trajectory the scene asks for under dir and
 * appends their observers to obs (room for 4) at *n_obs. ck, when not NULL, is a checkpoint's
 * record of ck_n bytes (named ck_name): each CSV is then resumed at its
 * place there (io/csv.h) and each observer's state restored. *out is set
 * even on failure (close it). ANET_OK or the failure. */
int run_outputs_open(run_outputs **out, const anet_scene *scene, const anet_sim *sim,
                     const char *dir, const void *ck, size_t ck_n, const char *ck_name,
                     anet_observer *obs, int *n_obs, anet_error *err);

/* Sets h's switched hook to switches.csv's, when the scene writes it. */
void run_outputs_switch_hook(run_outputs *o, anet_sim_hooks *h);

/* At a checkpoint: the rows so far put on the disk, and the sections
 * "OBSV", "SUMM", "STAT", "SWCH", "TRAJ" (each file's place, each observer's
 * state) into b.
 * ANET_OK or ANET_EIO. */
int run_outputs_checkpoint(run_outputs *o, anet_blob *b, anet_error *err);

/* The steps of a series every `every` time units from the start (each
 * the nearest step to k every): the smallest >= from and > last, or
 * INT64_MAX past the run's end. */
int64_t run_series_next(const anet_sim *sim, double every, int64_t last, int64_t from);

/* Closes the files (synced) and frees; NULL is a no-op. ANET_OK or the
 * first failure. */
int run_outputs_close(run_outputs *o, anet_error *err);

#endif
