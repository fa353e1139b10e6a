/* Forces: the only physics of a step.
 *
 * For the bond joining a (first end) and b, d = r_b - r_a, L = |d|:
 *   spring  F_a += K (L - b) d/L   (b = 1: rest length)
 *   active  F_a += w f s(L) d/L    (w f: the link's force this step; f > 0 pulls
 *                                   the ends together, f < 0 pushes them apart)
 * and F_b gets the opposite, so the net force is zero. s = 1 except below
 * the soft length (activity.cutoff), where it falls smoothly to 0 at L = 0
 * (bond.h, which also fixes the case L = 0). With il = 1/L and q = s/L both
 * are one coefficient times d:
 *   F_a += (K (1 - il) + w f q) d.
 *
 * Two kernels (docs/architecture.md). The portable one walks the lattice's
 * runs (lattice.h): per run it computes the force of every slot into a
 * scratch row, then adds it to the first ends and subtracts it from the
 * second ends, each a contiguous, vectorisable loop. The AVX-512 one walks
 * the sheet row by row and completes each node's force while its row is
 * processed, writing a stepper stage's update in the same pass
 * (anet_forces_eval).
 */
#ifndef ANET_FORCES_H
#define ANET_FORCES_H

#include "sim/lattice.h"

typedef struct anet_forces anet_forces;

/* Name of the kernel anet_forces_eval uses: "avx512" (the row kernel, 1/L
 * by vrsqrt14pd and one cubic correction; chosen where the CPU has AVX-512F and
 * the lattice has unit stiffness and lattice.c's layout) or "portable"
 * (correctly rounded sqrt and division, vectorised for SSE2/AVX2/AVX-512
 * clones that all give the same bits). ANET_KERNEL=portable in the
 * environment forces the latter. */
const char *anet_forces_kernel(const anet_forces *fw);

/* Work space for the kernel on lat (cutoff: the soft length, see above).
 * NULL if out of memory. */
anet_forces *anet_forces_alloc(const anet_lattice *lat, double cutoff);

/* Frees; NULL is a no-op. */
void anet_forces_free(anet_forces *fw);

/* Splits every evaluation over `threads` threads (clipped to 1 .. rows),
 * each taking a block of whole rows; 1 (the default) runs in the caller's
 * thread alone. The forces and stage outputs have the same bits for any
 * thread count: each node's force is summed in the same order whatever
 * the split (forces.c). 0, or -1 when the threads or their memory cannot
 * be had (then fw runs on one thread; should even that fail, fw may only
 * be freed). */
int anet_forces_set_threads(anet_forces *fw, int threads);

/* The threads evaluations run on. */
int anet_forces_threads(const anet_forces *fw);

/* Total force: (fx, fy) = F_spring + F_active at (x, y). fa is the per-slot
 * active force w f (NULL: springs only). Overwrites fx, fy (n_nodes each). */
void anet_forces_apply(anet_forces *fw, const double *x, const double *y, const double *fa,
                       double *fx, double *fy);

/* Like anet_forces_apply, and also (hx, hy) = F_spring/2 + F_active, the part
 * of the study's Heun corrector that is known at the predictor's point. */
void anet_forces_apply_split(anet_forces *fw, const double *x, const double *y, const double *fa,
                             double *fx, double *fy, double *hx, double *hy);

/* What anet_forces_eval writes, per node, from F = F_spring + F_active:
 *   f    = F                            (fx, fy non-NULL)
 *   h    = F_spring/2 + F_active        (hx, hy non-NULL)
 *   o    = b + a g + c F                (ox, oy non-NULL; gx, gy may be NULL)
 * so a stepper's stage (r* = r + dt F, say) is fused into the force loop.
 * o may be the same array as b, and as the positions (x, y) evaluated: the
 * kernel overwrites a node only after every force on it and every bond that
 * reads it is done. No other outputs may alias. */
typedef struct {
    double *fx, *fy;
    double *hx, *hy;
    double *ox, *oy;
    const double *bx, *by;
    const double *gx, *gy;
    double a, c;
} anet_forces_out;

/* The study's Heun step (stepper.h) in place, fused into one pass over the
 * rows where the AVX-512 kernel runs: the same bits as its two
 * evaluations (the predictor with outputs h and r*, then the corrector),
 * with r* and h in three rolling rows instead of full arrays. 1 if done;
 * 0 if this work space cannot (the portable kernel, or ANET_HEUN=unfused
 * in the environment when it was made): the caller then runs the two
 * evaluations. */
int anet_forces_heun(anet_forces *fw, double *x, double *y, const double *fa, double dt);

/* The straightforward bond loop (tension along the unit vector, gathers and
 * scatters through slot_a/slot_b): the yardstick of benchmarks and an
 * independent check in tests. Overwrites fx, fy. */
void anet_forces_apply_reference(const anet_lattice *lat, const double *x, const double *y,
                                 const double *fa, double cutoff, double *fx, double *fy);

/* Evaluates the forces at (x, y) (fa: per-slot active forces, NULL: springs
 * only) and writes the outputs out asks for. */
void anet_forces_eval(anet_forces *fw, const double *x, const double *y, const double *fa,
                      const anet_forces_out *out);

#endif
