/* H5MD 1.1 trajectories (HDF5, Debian's serial libhdf5): the positions of
 * a run's nodes, their stress, the observables and the active links' ON/OFF
 * states, one frame per append, readable while the run goes on.
 *
 *   /h5md                      version = [1, 1]; author (name), creator
 *                              (name "anet", version)
 *   /particles/all/box         dimension = 2, boundary = ["none", "none"]
 *   /particles/all/position    step Int64[F], time Float64[F],
 *                              value Float64[F][N][2]
 *   /particles/all/sigma_mean  value Float64[F][N]     (when stress)
 *   /particles/all/stress      value Float64[F][N][3]  (sxx, syy, sxy; when stress)
 *   /particles/all/active      UInt8[N]: 1 for a node on an active link
 *   /connectivity/bonds        Int32[n_bonds][2]    } particles_group: an object
 *   /connectivity/active_links Int32[n_active][2]   } reference to /particles/all
 *   /observables/force, rg, energy (Float64[F]), n_on (Int32[F])
 *   /observables/active_links_on  value UInt8[F][n_active] (when n_active > 0)
 *   /parameters                dt; scene: the resolved scene text
 *
 * Every time-dependent element's step and time are hard links to
 * position's (all are sampled at the same frames). Per-frame data are
 * chunked one frame per chunk (shuffle and deflate); step, time and the
 * scalars in chunks of 256 frames.
 *
 * Streaming: the file is created with the latest format and put in HDF5's
 * SWMR write mode once every object exists, so readers opening it with SWMR
 * read (h5py: File(path, "r", swmr=True), refresh()) follow the run. Each
 * append extends every time-dependent dataset by one row and flushes them
 * one by one, position/step last, then the whole file (superblock
 * included); a reader that takes the frame count from position/step sees
 * whole frames only. A writer killed between appends leaves every frame
 * appended so far: SWMR readers read them as they are; plain readers
 * (h5py without swmr, h5dump, h5ls) refuse the file ("file is already open
 * for write") until `h5clear -s` clears its status flags, which is then
 * safe (the superblock's end of file is current at every append).
 */
#ifndef ANET_H5MD_H
#define ANET_H5MD_H

#include <stdint.h>

#include "core/error.h"

typedef struct anet_h5md anet_h5md;

/* What a trajectory holds besides its frames (the network; copied into the
 * file at creation, not kept). */
typedef struct {
    int n_nodes;
    int n_bonds;                      /* the bonds kept in the network */
    const int *bond_a, *bond_b;       /* their node pairs */
    int n_active;                     /* active links (a subset of the bonds) */
    const int *active_a, *active_b;   /* their node pairs, in the order of the frames' `on` */
    const unsigned char *node_active; /* n_nodes: 1 for a node on an active link */
    int stress;                       /* frames carry per-node sigma_mean and (sxx, syy, sxy) */
    double dt;                        /* simulated time of one step */
    const char *creator_version;      /* anet's version string (NULL: "unknown") */
    const char *scene_text;           /* the resolved scene (text), stored under /parameters */
} anet_h5md_desc;

/* One frame. Steps must increase from frame to frame. */
typedef struct {
    int64_t step;
    double time;
    double force, rg, energy;
    int n_on;
    const double *x, *y;                        /* n_nodes */
    const unsigned char *on;                    /* n_active: 1 ON, 0 OFF */
    const double *sigma_mean, *sxx, *syy, *sxy; /* n_nodes each, when desc->stress */
} anet_h5md_frame;

/* Creates the trajectory at path (truncating it) with no frames, in SWMR
 * write mode. NULL with err set: ANET_EINPUT (a description that does not
 * hold together: counts, node indices), ANET_EIO (naming the path and what
 * HDF5 could not do), ANET_ENOMEM. */
anet_h5md *anet_h5md_create(const char *path, const anet_h5md_desc *d, anet_error *err);

/* Reopens a trajectory this module wrote for the same description, keeping
 * its first `frames` frames (those after are dropped), to append after them
 * (a resumed run). A file HDF5 will not reopen for writing but reads in
 * SWMR mode (a killed writer's: its status flags still say it is open) is
 * rebuilt: its first frames written to "<path>.tmp-<pid>", synced, renamed
 * over it. NULL with err set: ANET_EINPUT for a file that holds fewer whole
 * frames, another layout (nodes, bonds, active links, stress or not) or is
 * no anet trajectory; ANET_EIO, ANET_ENOMEM. The caller makes sure no
 * writer still has the file open. */
anet_h5md *anet_h5md_resume(const char *path, const anet_h5md_desc *d, int64_t frames,
                            anet_error *err);

/* Appends frame f to every time-dependent dataset and flushes the file, so
 * the frame is whole on the file when it returns. ANET_OK; ANET_EINPUT (a
 * step not after the last, a missing array); ANET_EIO (the datasets are cut
 * back to the frames before, as far as HDF5 still can). */
int anet_h5md_append(anet_h5md *h, const anet_h5md_frame *f, anet_error *err);

/* Puts the frames appended so far on the disk (fsync), as a checkpoint
 * needs before it counts them (an append leaves them with the operating
 * system, which a kill does not lose but a power cut may). ANET_OK or
 * ANET_EIO. */
int anet_h5md_sync(anet_h5md *h, anet_error *err);

/* The frames in the trajectory (those kept by a resume included). */
int64_t anet_h5md_frames(const anet_h5md *h);

/* Opens the trajectory at path for reading (anet render), in HDF5's SWMR
 * read mode: a file a run is still writing, or one a killed writer left,
 * reads as the whole frames it holds when opened. It must be an anet
 * trajectory of d's network (nodes, bonds, active links and active nodes,
 * as anet_h5md_resume checks them; d->stress and d's other fields are not
 * looked at: a trajectory with or without stress is read alike). NULL with
 * err set: ANET_EINPUT (not an HDF5 file, not anet's, another network: what
 * differs named), ANET_EIO, ANET_ENOMEM. anet_h5md_frames gives its frames,
 * anet_h5md_close closes it; appending to it fails (ANET_EIO). */
anet_h5md *anet_h5md_open_read(const char *path, const anet_h5md_desc *d, anet_error *err);

/* Frame i (0 .. anet_h5md_frames - 1) of a trajectory open for reading into
 * *f: step, time, force, rg, energy, n_on, the positions x, y and the
 * active links' states on (NULL without active links); no stress (NULL).
 * The arrays are the reader's, valid until the next read or the close.
 * ANET_OK, ANET_EINPUT (no such frame; h not open for reading), ANET_EIO. */
int anet_h5md_read(anet_h5md *h, int64_t i, anet_h5md_frame *f, anet_error *err);

/* Closes the file and frees h; ANET_EIO if HDF5 could not close it (h is
 * freed all the same). NULL is a no-op. */
int anet_h5md_close(anet_h5md *h, anet_error *err);

#endif
