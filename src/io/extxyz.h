/* Reading extended XYZ trajectories, as anet writes them (run/trajectory.h)
 * and as ASE and OVITO do: a block per frame, its first line the number of
 * nodes, its second `key=value` pairs (values quoted with "..." when they
 * hold spaces) with Properties=name:type:count:... naming the columns of
 * the node lines that follow. Only what `anet render` needs is kept: the
 * positions (the `pos` property's first two columns) and the values Time,
 * step, force and links_on; a frame without one of them is read, with the
 * value missing (NaN, -1, NULL).
 *
 * Every fault is an ANET_EINPUT naming the file and line: a count that is
 * not a number or beyond ANET_XYZ_MAX_NODES, a Properties without pos, a
 * node line with too few fields or a field that is not a number, a frame
 * cut short, a line longer than ANET_XYZ_MAX_LINE.
 */
#ifndef ANET_EXTXYZ_H
#define ANET_EXTXYZ_H

#include <stdint.h>

#include "core/error.h"

#define ANET_XYZ_MAX_NODES 10000000
#define ANET_XYZ_MAX_LINE  (64 << 20)

typedef struct anet_xyz_reader anet_xyz_reader;

/* A frame; its arrays belong to the reader and hold until the next read. */
typedef struct {
    int n;                /* nodes */
    int line;             /* the line of its count in the file */
    double time;          /* Time=; NaN when absent */
    int64_t step;         /* step=; -1 when absent */
    double force;         /* force=; NaN when absent */
    const char *links_on; /* links_on= (one character per active link); NULL when absent */
    const double *x, *y;
} anet_xyz_frame;

/* Opens path for reading. NULL with err set (ANET_EIO). */
anet_xyz_reader *anet_xyz_open(const char *path, anet_error *err);

/* The next frame into *fr: 1, or 0 at the end of the file, or -1 with err
 * set (ANET_EINPUT naming the file and line; ANET_ENOMEM; ANET_EIO). */
int anet_xyz_next(anet_xyz_reader *r, anet_xyz_frame *fr, anet_error *err);

/* Closes; NULL is a no-op. */
void anet_xyz_close(anet_xyz_reader *r);

#endif
