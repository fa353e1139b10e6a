#include "sim/forces.h"

#include "core/team.h"
#include "sim/bond.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define ANET_HAVE_AVX512 1
#endif

static int imax(int a, int b)
{
    return a > b ? a : b;
}

static int imin(int a, int b)
{
    return a < b ? a : b;
}

/* A block of rows j0 .. j1-1: the whole sheet, or one thread's share, with
 * its own scratch. */
typedef struct {
    int j0, j1;
    double *pending;           /* AVX-512 row kernel: 2 pending rows, 32 doubles per chunk */
    double *lo_x, *lo_y;       /* threads: a copy of row j0-1 (j0 > 0) */
    double *hi_x, *hi_y;       /* threads: a copy of row j1 (j1 < rows) */
    double *lo2_x, *lo2_y;     /* threads, fused Heun: a copy of row j0-2 (j0 > 1) */
    double *hi2_x, *hi2_y;     /* threads, fused Heun: a copy of row j1+1 (j1 < rows-1) */
    double *ring;              /* fused Heun: r* and h of 3 rows (x, y each), 12 rows */
    double *pending2;          /* fused Heun: the corrector's 2 pending rows */
    double *tx, *ty, *ux, *uy; /* portable: per-run scratch rows */
} rows_block;

struct anet_forces {
    const anet_lattice *lat;
    int simd;             /* 1: the AVX-512 kernel */
    int fused;            /* 1: anet_forces_heun fuses the two stages of Heun (AVX-512) */
    double ls, ils;       /* soft length (bond.h) and its inverse (0 for ls = 0) */
    double ls2;           /* the row kernel's test: max(ls^2, ANET_BOND_TINY2) */
    double *node[2];      /* portable eval: F when the caller does not keep it */
    unsigned char *kmask; /* per row and chunk: kept-bond lane masks (h, v, d) */
    int chunks;           /* chunks of 8 nodes per row */
    int threads;          /* blocks, one per member of team */
    rows_block *blocks;
    anet_team *team; /* NULL for one thread */
};

/* The AVX-512 kernel walks the sheet row by row and finds a node's slots by
 * the layout lattice.c builds (lattice.h): horizontal slot of node k is k,
 * vertical slot n-1+k, diagonal slot of row pair j starts at
 * (n-1) + (rows-1) cols + j (cols-1). True if lat is laid out so. */
static int rows_layout(const anet_lattice *lat)
{
    int n = lat->n_nodes, rows = lat->rows, cols = lat->cols;
    if (lat->n_runs != (rows > 1 ? 2 + rows - 1 : 1))
        return 0;
    const anet_run *r = lat->runs;
    if (r[0].s0 != 0 || r[0].a0 != 0 || r[0].off != 1 || r[0].len != n - 1)
        return 0;
    if (rows == 1)
        return 1;
    if (r[1].s0 != n - 1 || r[1].a0 != 0 || r[1].off != cols || r[1].len != (rows - 1) * cols)
        return 0;
    for (int j = 0; j < rows - 1; j++) {
        const anet_run *d = &r[2 + j];
        int s0 = (n - 1) + (rows - 1) * cols + j * (cols - 1);
        int even = j % 2 == 0;
        if (d->s0 != s0 || d->len != cols - 1 || d->a0 != j * cols + (even ? 1 : 0) ||
            d->off != (even ? cols - 1 : cols + 1))
            return 0;
    }
    return 1;
}

/* Lane masks of the kept bonds (km = K = 1; removed bonds and padding 0) of
 * each row's chunks, in the order the row kernel visits its slots: the
 * horizontal slot of node i, the vertical one, the diagonal one (lattice.h).
 * Built once: the work space must be made after dilution. */
static void build_kmask(anet_forces *fw)
{
    const anet_lattice *lat = fw->lat;
    int n = lat->n_nodes, rows = lat->rows, cols = lat->cols;
    for (int j = 0; j < rows; j++)
        for (int c = 0; c < fw->chunks; c++) {
            unsigned char *mk = fw->kmask + ((size_t)j * fw->chunks + c) * 3;
            for (int l = 0; l < 8; l++) {
                int i = 8 * c + l;
                if (i >= cols)
                    break;
                int sh = j * cols + i, sv = (n - 1) + j * cols + i;
                int sd = (n - 1) + (rows - 1) * cols + j * (cols - 1) + i;
                if (i < cols - 1 && lat->km[sh] != 0.0)
                    mk[0] |= (unsigned char)(1u << l);
                if (j < rows - 1 && lat->km[sv] != 0.0)
                    mk[1] |= (unsigned char)(1u << l);
                if (j < rows - 1 && i < cols - 1 && lat->km[sd] != 0.0)
                    mk[2] |= (unsigned char)(1u << l);
            }
        }
}

/* The row kernel takes every kept bond's stiffness as K = 1, as the model
 * does (lattice.c sets km to 1 or 0); a lattice with other stiffnesses uses
 * the portable kernel. */
static int unit_stiffness(const anet_lattice *lat)
{
    for (int s = 0; s < lat->n_slots; s++)
        if (lat->km[s] != 0.0 && lat->km[s] != 1.0)
            return 0;
    return 1;
}

/* Frees the blocks and the team. */
static void free_blocks(anet_forces *fw)
{
    anet_team_free(fw->team);
    fw->team = NULL;
    for (int t = 0; fw->blocks != NULL && t < fw->threads; t++) {
        rows_block *b = &fw->blocks[t];
        free(b->pending);
        free(b->pending2);
        double *arrays[] = {b->lo_x,  b->lo_y, b->hi_x, b->hi_y, b->lo2_x, b->lo2_y, b->hi2_x,
                            b->hi2_y, b->ring, b->tx,   b->ty,   b->ux,    b->uy};
        for (size_t i = 0; i < sizeof arrays / sizeof arrays[0]; i++)
            free(arrays[i]);
    }
    free(fw->blocks);
    fw->blocks = NULL;
    fw->threads = 0;
}

/* The longest stretch of a run's slots that nodes n0 .. n1-1 need. */
static int slots_needed(const anet_lattice *lat, int n0, int n1)
{
    int m = 1;
    for (int r = 0; r < lat->n_runs; r++) {
        const anet_run *run = &lat->runs[r];
        int k0 = imax(0, n0 - run->a0), k1 = imin(run->len + run->off, n1 - run->a0);
        int s0 = imax(0, k0 - run->off), s1 = imin(run->len, k1);
        m = imax(m, s1 - s0);
    }
    return m;
}

/* Splits the rows into `threads` blocks (as even as whole rows allow) with
 * their scratch, and the team that runs them. */
static int make_blocks(anet_forces *fw, int threads)
{
    const anet_lattice *lat = fw->lat;
    const int rows = lat->rows, cols = lat->cols;
    fw->threads = threads;
    fw->blocks = calloc((size_t)threads, sizeof *fw->blocks);
    if (fw->blocks == NULL)
        return -1;
    for (int t = 0; t < threads; t++) {
        rows_block *b = &fw->blocks[t];
        b->j0 = (int)((long)rows * t / threads);
        b->j1 = (int)((long)rows * (t + 1) / threads);
        b->pending = aligned_alloc(64, (size_t)2 * fw->chunks * 32 * sizeof(double));
        if (b->pending == NULL)
            return -1;
        memset(b->pending, 0, (size_t)2 * fw->chunks * 32 * sizeof(double));
        if (threads > 1) {
            double **halo[] = {&b->lo_x,  &b->lo_y,  &b->hi_x,  &b->hi_y,
                               &b->lo2_x, &b->lo2_y, &b->hi2_x, &b->hi2_y};
            for (int i = 0; i < 8; i++)
                if ((*halo[i] = malloc((size_t)cols * sizeof(double))) == NULL)
                    return -1;
        }
        if (fw->simd) {
            b->pending2 = aligned_alloc(64, (size_t)2 * fw->chunks * 32 * sizeof(double));
            b->ring = malloc((size_t)12 * cols * sizeof(double));
            if (b->pending2 == NULL || b->ring == NULL)
                return -1;
        }
        if (!fw->simd) {
            size_t m = (size_t)slots_needed(lat, b->j0 * cols, b->j1 * cols);
            double **scratch[] = {&b->tx, &b->ty, &b->ux, &b->uy};
            for (int i = 0; i < 4; i++)
                if ((*scratch[i] = malloc(m * sizeof(double))) == NULL)
                    return -1;
        }
    }
    if (threads > 1 && (fw->team = anet_team_alloc(threads)) == NULL)
        return -1;
    return 0;
}

anet_forces *anet_forces_alloc(const anet_lattice *lat, double cutoff)
{
    anet_forces *fw = calloc(1, sizeof *fw);
    if (fw == NULL)
        return NULL;
    fw->lat = lat;
    fw->ls = cutoff;
    fw->ils = cutoff > 0.0 ? 1.0 / cutoff : 0.0;
    fw->ls2 = cutoff * cutoff > ANET_BOND_TINY2 ? cutoff * cutoff : ANET_BOND_TINY2;
#ifdef ANET_HAVE_AVX512
    const char *env = getenv("ANET_KERNEL");
    fw->simd = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
               __builtin_cpu_supports("fma") && __builtin_cpu_supports("bmi2") &&
               !(env && strcmp(env, "portable") == 0);
#endif
    if (fw->simd && !(rows_layout(lat) && unit_stiffness(lat)))
        fw->simd = 0;
    const char *heun = getenv("ANET_HEUN");
    fw->fused = fw->simd && !(heun && strcmp(heun, "unfused") == 0);
    for (int i = 0; i < 2; i++)
        fw->node[i] = malloc((size_t)lat->n_nodes * sizeof(double));
    fw->chunks = (lat->cols + 7) / 8;
    fw->kmask = calloc((size_t)lat->rows * fw->chunks * 3, 1);
    if (!fw->node[0] || !fw->node[1] || !fw->kmask || make_blocks(fw, 1) != 0) {
        anet_forces_free(fw);
        return NULL;
    }
    if (fw->simd)
        build_kmask(fw);
    return fw;
}

int anet_forces_set_threads(anet_forces *fw, int threads)
{
    threads = imax(1, imin(threads, fw->lat->rows));
    if (threads == fw->threads)
        return 0;
    free_blocks(fw);
    if (make_blocks(fw, threads) == 0)
        return 0;
    free_blocks(fw);
    (void)make_blocks(fw, 1);
    return -1;
}

int anet_forces_threads(const anet_forces *fw)
{
    return fw->threads;
}

void anet_forces_free(anet_forces *fw)
{
    if (fw == NULL)
        return;
    free_blocks(fw);
    for (int i = 0; i < 2; i++)
        free(fw->node[i]);
    free(fw->kmask);
    free(fw);
}

const char *anet_forces_kernel(const anet_forces *fw)
{
    return fw->simd ? "avx512" : "portable";
}

/* The portable kernels are compiled for several instruction sets and the
 * best is chosen at load time. Strict ISO C (no FMA contraction) and
 * correctly rounded sqrt and division make every clone produce identical
 * bits. */
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define ANET_CLONES __attribute__((target_clones("default", "avx2", "arch=x86-64-v4")))
#else
#define ANET_CLONES
#endif

/* Per-slot force on the first end, c d, for one run: springs only (fa NULL),
 * total, and with (ux, uy) non-NULL also the split part F_spring/2 + F_active.
 * The law is bond.h's, with q = x (3 - 2 x) / ls written branch-free. */
ANET_CLONES
static void bonds_portable(int len, const double *restrict xa, const double *restrict ya,
                           const double *restrict xb, const double *restrict yb,
                           const double *restrict km, const double *restrict fa, double ls,
                           double ils, double *restrict tx, double *restrict ty,
                           double *restrict ux, double *restrict uy)
{
    if (fa == NULL) {
        for (int k = 0; k < len; k++) {
            double dx = xb[k] - xa[k], dy = yb[k] - ya[k];
            double r2 = dx * dx + dy * dy;
            double il = r2 > ANET_BOND_TINY2 ? 1.0 / sqrt(r2) : 0.0;
            double c = km[k] * (1.0 - il);
            tx[k] = c * dx;
            ty[k] = c * dy;
        }
        return;
    }
    for (int k = 0; k < len; k++) {
        double dx = xb[k] - xa[k], dy = yb[k] - ya[k];
        double r2 = dx * dx + dy * dy;
        double l = sqrt(r2);
        double il = r2 > ANET_BOND_TINY2 ? 1.0 / l : 0.0;
        double x = l * ils;
        double q = l < ls ? x * (3.0 - 2.0 * x) * ils : il;
        double cs = km[k] * (1.0 - il), ca = fa[k] * q;
        tx[k] = (cs + ca) * dx;
        ty[k] = (cs + ca) * dy;
        if (ux != NULL) {
            ux[k] = (0.5 * cs + ca) * dx;
            uy[k] = (0.5 * cs + ca) * dy;
        }
    }
}

#ifdef ANET_HAVE_AVX512
/* lanes 0 .. left-1 of 8 (0 <= left). bzhi reads only the low 8 bits of
 * its index, so left is clipped to 8 first: unclipped, the chunks 256 to
 * 263 nodes before a row's end got the mask of 0 to 7 nodes. */
__attribute__((target("bmi2"))) static inline __mmask8 lanes_bzhi(int left)
{
    return (__mmask8)_bzhi_u32(0xffu, (unsigned)(left < 8 ? left : 8));
}

/* Row kernel. Row j owns its horizontal bonds and the bonds to row j+1; the
 * force on a node of row j is complete once row j is done, because the
 * bonds from row j-1 left their share in a pending row P. Per chunk of 8
 * nodes of row j:
 *   F = t_h - t_h(shifted by one) + t_v + t_d - P_j
 * where the bonds from row j-1 left in P_j the forces on their lower ends
 * (their upper ends get the opposite), formed from registers by lane
 * shifts. The same for the
 * split part u (F_spring/2 + F_active). Positions are loaded once per chunk
 * and the stage's outputs written as soon as a chunk is complete: memory
 * traffic, not arithmetic, bounds this loop. */
/* The row kernel's chunk, written once for a vector of W doubles (prefix P
 * of the intrinsics): 8 (zmm) for the chunks of a row, 4 (ymm) for a row's
 * last chunk when at most 4 nodes are left (cols = 50 leaves 2), which then
 * costs half. */
#define ANET_ROW_KERNEL(SUF, V, P, SHIFT)                                                          \
    typedef struct {                                                                               \
        V tx, ty, ux, uy;                                                                          \
    } slots##SUF;                                                                                  \
    typedef struct {                                                                               \
        V hx, hy, hux, huy, dx, dy, dux, duy;                                                      \
    } carry##SUF;                                                                                  \
                                                                                                   \
    /* [prev[W-1], t[0..W-2]] */                                                                   \
    __attribute__((target("avx512f,avx512vl"), always_inline)) static inline V shift##SUF(V t,     \
                                                                                          V prev)  \
    {                                                                                              \
        return P##_castsi##SUF##_pd(                                                               \
            P##_alignr_epi64(P##_castpd_si##SUF(t), P##_castpd_si##SUF(prev), SHIFT));             \
    }                                                                                              \
                                                                                                   \
    /* Slot forces for unit stiffness; lanes outside m (not a kept bond) give                      \
     * zero, so m is the kept-bond mask and no stiffness is loaded. 1/L by                         \
     * vrsqrt14pd and a cubic correction; the active law is bond.h's. With                         \
     * soft_path 0 (the hot path) q = 1/L, and the lanes below                                     \
     * ls2 = max(ls^2, ANET_BOND_TINY2), whose result is then wrong, go to                         \
     * *soft; the caller recomputes those slots with soft_path 1: q =                              \
     * x (3 - 2 x) / ls below ls (x = L / ls), 1/L = 0 where the bond has no                       \
     * direction. Most chunks of most sheets have no bond that short. */                           \
    __attribute__((target("avx512f,avx512vl,fma"),                                                 \
                   always_inline)) static inline slots##SUF unit##SUF(__mmask8 m, V xa, V ya,      \
                                                                      V xb, V yb,                  \
                                                                      const double *fa, V ls2,     \
                                                                      V ils, __mmask8 *soft,       \
                                                                      const int soft_path)         \
    {                                                                                              \
        const V one = P##_set1_pd(1.0), half = P##_set1_pd(0.5);                                   \
        const V c2 = P##_set1_pd(3.0 / 8.0), c3 = P##_set1_pd(5.0 / 16.0);                         \
        V dx = P##_sub_pd(xb, xa), dy = P##_sub_pd(yb, ya);                                        \
        V r2 = P##_fmadd_pd(dx, dx, P##_mul_pd(dy, dy));                                           \
        V g0 = P##_rsqrt14_pd(r2);                                                                 \
        V e = P##_fnmadd_pd(r2, P##_mul_pd(g0, g0), one);                                          \
        V p = P##_fmadd_pd(e, P##_fmadd_pd(e, P##_fmadd_pd(e, c3, c2), half), one);                \
        slots##SUF s;                                                                              \
        if (fa != NULL) {                                                                          \
            V w = P##_maskz_loadu_pd(m, fa);                                                       \
            V g = P##_maskz_mul_pd(m, g0, p), q = g;                                               \
            if (soft_path) {                                                                       \
                g = P##_maskz_mov_pd(                                                              \
                    P##_mask_cmp_pd_mask(m, r2, P##_set1_pd(ANET_BOND_TINY2), _CMP_GT_OQ), g);     \
                V x = P##_mul_pd(P##_mul_pd(r2, g), ils);                                          \
                V qs = P##_mul_pd(                                                                 \
                    P##_mul_pd(x, P##_fnmadd_pd(P##_set1_pd(2.0), x, P##_set1_pd(3.0))), ils);     \
                q = P##_mask_blend_pd(P##_mask_cmp_pd_mask(m, r2, ls2, _CMP_LT_OQ), g, qs);        \
            } else {                                                                               \
                *soft = P##_mask_cmp_pd_mask(m, r2, ls2, _CMP_LT_OQ);                              \
            }                                                                                      \
            V cs = P##_maskz_sub_pd(m, one, g); /* K (1 - 1/L), K = 1 */                           \
            V c = P##_fmadd_pd(w, q, cs);                                                          \
            V h = P##_fmadd_pd(w, q, P##_mul_pd(half, cs));                                        \
            s.tx = P##_mul_pd(c, dx);                                                              \
            s.ty = P##_mul_pd(c, dy);                                                              \
            s.ux = P##_mul_pd(h, dx);                                                              \
            s.uy = P##_mul_pd(h, dy);                                                              \
        } else {                                                                                   \
            __mmask8 far = P##_mask_cmp_pd_mask(m, r2, P##_set1_pd(ANET_BOND_TINY2), _CMP_GT_OQ);  \
            V g = P##_maskz_mul_pd(far, g0, p);                                                    \
            V cs = P##_maskz_sub_pd(m, one, g); /* K (1 - 1/L), K = 1 */                           \
            s.tx = P##_mul_pd(cs, dx);                                                             \
            s.ty = P##_mul_pd(cs, dy);                                                             \
            s.ux = s.uy = P##_setzero_pd(); /* unused: split needs fa */                           \
        }                                                                                          \
        return s;                                                                                  \
    }                                                                                              \
                                                                                                   \
    /* o[lanes of m] = b + c f (+ a g) */                                                          \
    __attribute__((target("avx512f,avx512vl,fma"), always_inline)) static inline void out##SUF(    \
        double *o, const double *b, const double *g, double a, double c, __mmask8 m, V f,          \
        const int want_g)                                                                          \
    {                                                                                              \
        V v = P##_fmadd_pd(P##_set1_pd(c), f, P##_maskz_loadu_pd(m, b));                           \
        if (want_g)                                                                                \
            v = P##_fmadd_pd(P##_set1_pd(a), P##_maskz_loadu_pd(m, g), v);                         \
        P##_mask_storeu_pd(o, m, v);                                                               \
    }                                                                                              \
                                                                                                   \
    /* One chunk of W nodes of row j starting at node i of the row (see                            \
     * row_pass). pin/pout: this chunk's pending block (32 doubles). */                            \
    __attribute__((target("avx512f,avx512vl,fma"), always_inline)) static inline void chunk##SUF(  \
        const anet_forces_out *out, int node, __mmask8 m, __mmask8 mh, const unsigned char *mk,    \
        const double *pin, double *pout, const double *xr, const double *yr, const double *xu,     \
        const double *yu, const double *fah, const double *fav, const double *fad, carry##SUF *k,  \
        V ls2, V ils, const int split, const int want_f, const int want_h, const int want_o,       \
        const int want_g, const int even, const int up)                                            \
    {                                                                                              \
        V xa = P##_maskz_loadu_pd(m, xr), ya = P##_maskz_loadu_pd(m, yr);                          \
        V xn = P##_maskz_loadu_pd(mh, xr + 1), yn = P##_maskz_loadu_pd(mh, yr + 1);                \
        /* the slots: horizontal (i) -> (i+1), i <= cols-2; vertical and                           \
         * diagonal to row j+1; those with a bond below the soft length again */                   \
        __mmask8 s0 = 0, s1 = 0, s2 = 0;                                                           \
        slots##SUF sh = unit##SUF(mk[0], xa, ya, xn, yn, fah, ls2, ils, &s0, 0), sv = sh, sd = sh; \
        V xv = xa, yv = ya, xd0 = xa, yd0 = ya, xd1 = xa, yd1 = ya;                                \
        if (up) {                                                                                  \
            xv = P##_maskz_loadu_pd(m, xu);                                                        \
            yv = P##_maskz_loadu_pd(m, yu);                                                        \
            xd0 = even ? xn : xa;                                                                  \
            yd0 = even ? yn : ya;                                                                  \
            xd1 = P##_maskz_loadu_pd(mh, even ? xu : xu + 1);                                      \
            yd1 = P##_maskz_loadu_pd(mh, even ? yu : yu + 1);                                      \
            sv = unit##SUF(mk[1], xa, ya, xv, yv, fav, ls2, ils, &s1, 0);                          \
            sd = unit##SUF(mk[2], xd0, yd0, xd1, yd1, fad, ls2, ils, &s2, 0);                      \
        }                                                                                          \
        if (__builtin_expect((s0 | s1 | s2) != 0, 0)) {                                            \
            if (s0)                                                                                \
                sh = unit##SUF(mk[0], xa, ya, xn, yn, fah, ls2, ils, NULL, 1);                     \
            if (s1)                                                                                \
                sv = unit##SUF(mk[1], xa, ya, xv, yv, fav, ls2, ils, NULL, 1);                     \
            if (s2)                                                                                \
                sd = unit##SUF(mk[2], xd0, yd0, xd1, yd1, fad, ls2, ils, NULL, 1);                 \
        }                                                                                          \
        V fx =                                                                                     \
            P##_sub_pd(P##_sub_pd(sh.tx, shift##SUF(sh.tx, k->hx)), P##_maskz_loadu_pd(m, pin));   \
        V fy = P##_sub_pd(P##_sub_pd(sh.ty, shift##SUF(sh.ty, k->hy)),                             \
                          P##_maskz_loadu_pd(m, pin + 8));                                         \
        V hx = P##_setzero_pd(), hy = hx;                                                          \
        k->hx = sh.tx;                                                                             \
        k->hy = sh.ty;                                                                             \
        if (split) {                                                                               \
            hx = P##_sub_pd(P##_sub_pd(sh.ux, shift##SUF(sh.ux, k->hux)),                          \
                            P##_maskz_loadu_pd(m, pin + 16));                                      \
            hy = P##_sub_pd(P##_sub_pd(sh.uy, shift##SUF(sh.uy, k->huy)),                          \
                            P##_maskz_loadu_pd(m, pin + 24));                                      \
            k->hux = sh.ux;                                                                        \
            k->huy = sh.uy;                                                                        \
        }                                                                                          \
        if (up) {                                                                                  \
            /* the diagonal's share of row j (shifted for even rows) and of                        \
             * row j+1 (shifted for odd rows) */                                                   \
            V djx = even ? shift##SUF(sd.tx, k->dx) : sd.tx;                                       \
            V djy = even ? shift##SUF(sd.ty, k->dy) : sd.ty;                                       \
            V dpx = even ? sd.tx : shift##SUF(sd.tx, k->dx);                                       \
            V dpy = even ? sd.ty : shift##SUF(sd.ty, k->dy);                                       \
            fx = P##_add_pd(fx, P##_add_pd(sv.tx, djx));                                           \
            fy = P##_add_pd(fy, P##_add_pd(sv.ty, djy));                                           \
            P##_mask_storeu_pd(pout, m, P##_add_pd(sv.tx, dpx));                                   \
            P##_mask_storeu_pd(pout + 8, m, P##_add_pd(sv.ty, dpy));                               \
            k->dx = sd.tx;                                                                         \
            k->dy = sd.ty;                                                                         \
            if (split) {                                                                           \
                V ejx = even ? shift##SUF(sd.ux, k->dux) : sd.ux;                                  \
                V ejy = even ? shift##SUF(sd.uy, k->duy) : sd.uy;                                  \
                V epx = even ? sd.ux : shift##SUF(sd.ux, k->dux);                                  \
                V epy = even ? sd.uy : shift##SUF(sd.uy, k->duy);                                  \
                hx = P##_add_pd(hx, P##_add_pd(sv.ux, ejx));                                       \
                hy = P##_add_pd(hy, P##_add_pd(sv.uy, ejy));                                       \
                P##_mask_storeu_pd(pout + 16, m, P##_add_pd(sv.ux, epx));                          \
                P##_mask_storeu_pd(pout + 24, m, P##_add_pd(sv.uy, epy));                          \
                k->dux = sd.ux;                                                                    \
                k->duy = sd.uy;                                                                    \
            }                                                                                      \
        }                                                                                          \
        if (want_h && !split) { /* springs only: the split part is F/2 */                          \
            hx = P##_mul_pd(P##_set1_pd(0.5), fx);                                                 \
            hy = P##_mul_pd(P##_set1_pd(0.5), fy);                                                 \
        }                                                                                          \
        if (want_f) {                                                                              \
            P##_mask_storeu_pd(out->fx + node, m, fx);                                             \
            P##_mask_storeu_pd(out->fy + node, m, fy);                                             \
        }                                                                                          \
        if (want_h) {                                                                              \
            P##_mask_storeu_pd(out->hx + node, m, hx);                                             \
            P##_mask_storeu_pd(out->hy + node, m, hy);                                             \
        }                                                                                          \
        if (want_o) {                                                                              \
            out##SUF(out->ox + node, out->bx + node, want_g ? out->gx + node : NULL, out->a,       \
                     out->c, m, fx, want_g);                                                       \
            out##SUF(out->oy + node, out->by + node, want_g ? out->gy + node : NULL, out->a,       \
                     out->c, m, fy, want_g);                                                       \
        }                                                                                          \
    }

ANET_ROW_KERNEL(512, __m512d, _mm512, 7)
ANET_ROW_KERNEL(256, __m256d, _mm256, 3)

/* the upper half of a zmm, the carry into a ymm chunk */
__attribute__((target("avx512f"))) static inline __m256d upper(__m512d v)
{
    return _mm512_extractf64x4_pd(v, 1);
}

/* The outputs of o for the row that starts at node base. */
static inline anet_forces_out row_out(const anet_forces_out *o, size_t base)
{
    anet_forces_out r = *o;
    double **w[] = {&r.fx, &r.fy, &r.hx, &r.hy, &r.ox, &r.oy};
    for (int i = 0; i < 6; i++)
        if (*w[i] != NULL)
            *w[i] += base;
    const double **c[] = {&r.bx, &r.by, &r.gx, &r.gy};
    for (int i = 0; i < 4; i++)
        if (*c[i] != NULL)
            *c[i] += base;
    return r;
}

/* One row of the row kernel (even, up: constants at every call). The
 * diagonal slot sd0 + i of row pair j joins (i+1, j) to (i, j+1) for even j
 * and (i, j) to (i+1, j+1) for odd j (lattice.h), so in both cases lane i of
 * a chunk holds slot sd0 + i and one of its ends needs a lane shift:
 *   even j: F_j(i) += t_d(i-1), P_{j+1}(i) = t_v(i) + t_d(i)
 *   odd j:  F_j(i) += t_d(i),   P_{j+1}(i) = t_v(i) + t_d(i-1).
 * xr, yr: row j's positions; xu, yu: row j+1's (either may be a copy, see
 * rows_block); out: the outputs of row j (row_out); pending: the block's
 * two pending rows. */
__attribute__((target("avx512f,avx512vl,fma,bmi2"), always_inline)) static inline void
row_pass(anet_forces *fw, const double *xr, const double *yr, const double *xu, const double *yu,
         const double *fa, const anet_forces_out *out, int j, double *pending, const int split,
         const int want_f, const int want_h, const int want_o, const int want_g, const int even,
         const int up)
{
    const anet_lattice *lat = fw->lat;
    const int rows = lat->rows, cols = lat->cols, n = lat->n_nodes;
    const int base = j * cols;
    const double *fah = fa ? fa + base : NULL, *fav = fa ? fa + (n - 1) + base : NULL;
    const double *fad = fa ? fa + (n - 1) + (rows - 1) * cols + j * (cols - 1) : NULL;
    const unsigned char *mk = fw->kmask + (size_t)j * fw->chunks * 3;
    /* pending rows: per chunk 8 x, 8 y of the forces, then 8 x, 8 y of the split part */
    const double *pin = pending + (size_t)(j % 2) * fw->chunks * 32;
    double *pout = pending + (size_t)((j + 1) % 2) * fw->chunks * 32;
    const __m512d zero = _mm512_setzero_pd();
    carry512 k = {zero, zero, zero, zero, zero, zero, zero, zero};
    int i = 0;
    for (; cols - i > 4; i += 8, mk += 3, pin += 32, pout += 32)
        chunk512(out, i, lanes_bzhi(cols - i), lanes_bzhi(cols - 1 - i), mk, pin, pout, xr + i,
                 yr + i, xu + i, yu + i, fah ? fah + i : NULL, fav ? fav + i : NULL,
                 fad ? fad + i : NULL, &k, _mm512_set1_pd(fw->ls2), _mm512_set1_pd(fw->ils), split,
                 want_f, want_h, want_o, want_g, even, up);
    if (i < cols) {
        carry256 q = {upper(k.hx), upper(k.hy), upper(k.hux), upper(k.huy),
                      upper(k.dx), upper(k.dy), upper(k.dux), upper(k.duy)};
        chunk256(out, i, lanes_bzhi(cols - i), lanes_bzhi(cols - 1 - i), mk, pin, pout, xr + i,
                 yr + i, xu + i, yu + i, fah ? fah + i : NULL, fav ? fav + i : NULL,
                 fad ? fad + i : NULL, &q, _mm256_set1_pd(fw->ls2), _mm256_set1_pd(fw->ils), split,
                 want_f, want_h, want_o, want_g, even, up);
    }
}

/* Rows j0 .. j1-1 of the sheet (the whole sheet, or one thread's block).
 * The forces on row j0 from the bonds of row j0-1 are that row's pending
 * share: a block that starts above row 0 computes them first, by a pass
 * over row j0-1 that writes nothing else (the same arithmetic as the pass
 * of the block below, so every node's force has the same bits for any
 * split). Rows outside the block are read from lo (row j0-1) and hi (row
 * j1), copies made before any block writes: a stage may update the
 * positions in place. */
__attribute__((target("avx512f,avx512vl,fma,bmi2"), always_inline)) static inline void
rows_body(anet_forces *fw, const double *x, const double *y, const double *fa,
          const anet_forces_out *out, const rows_block *b, const int has_fa, const int want_f,
          const int want_h, const int want_o, const int want_g)
{
    const int rows = fw->lat->rows, cols = fw->lat->cols;
    const int split = want_h && has_fa;
    if (!has_fa)
        fa = NULL;
    /* pending rows, double-buffered: read row j, write row j+1 */
    memset(b->pending, 0, (size_t)2 * fw->chunks * 32 * sizeof(double));
    if (b->j0 > 0) {
        const int j = b->j0 - 1;
        const double *xu = x + (size_t)b->j0 * cols, *yu = y + (size_t)b->j0 * cols;
        if (j % 2 == 0)
            row_pass(fw, b->lo_x, b->lo_y, xu, yu, fa, out, j, b->pending, split, 0, 0, 0, 0, 1, 1);
        else
            row_pass(fw, b->lo_x, b->lo_y, xu, yu, fa, out, j, b->pending, split, 0, 0, 0, 0, 0, 1);
    }
    for (int j = b->j0; j < b->j1; j++) {
        const int up = j < rows - 1;
        const double *xr = x + (size_t)j * cols, *yr = y + (size_t)j * cols;
        const int own = j + 1 < b->j1 || b->hi_x == NULL;
        const double *xu = own ? xr + cols : b->hi_x, *yu = own ? yr + cols : b->hi_y;
        const anet_forces_out ro = row_out(out, (size_t)j * cols);
#define ROW(e, u)                                                                                  \
    row_pass(fw, xr, yr, xu, yu, fa, &ro, j, b->pending, split, want_f, want_h, want_o, want_g, e, \
             u)
        if (up && j % 2 == 0)
            ROW(1, 1);
        else if (up)
            ROW(0, 1);
        else if (j % 2 == 0)
            ROW(1, 0);
        else
            ROW(0, 0);
#undef ROW
    }
}

#define ROWS_VARIANT(fa_, f_, h_, o_, g_)                                                          \
    __attribute__((target("avx512f,avx512vl,fma,bmi2"))) static void rows_##fa_##f_##h_##o_##g_(   \
        anet_forces *fw, const double *x, const double *y, const double *fa,                       \
        const anet_forces_out *out, const rows_block *b)                                           \
    {                                                                                              \
        rows_body(fw, x, y, fa, out, b, fa_, f_, h_, o_, g_);                                      \
    }
#define ROWS_G(fa_, f_, h_)                                                                        \
    ROWS_VARIANT(fa_, f_, h_, 0, 0) ROWS_VARIANT(fa_, f_, h_, 1, 0) ROWS_VARIANT(fa_, f_, h_, 1, 1)
#define ROWS_H(fa_, f_) ROWS_G(fa_, f_, 0) ROWS_G(fa_, f_, 1)
ROWS_H(0, 0)
ROWS_H(0, 1)
ROWS_H(1, 0)
ROWS_H(1, 1)

typedef void (*rows_fn)(anet_forces *, const double *, const double *, const double *,
                        const anet_forces_out *, const rows_block *);

/* [has fa][f][h][o mode: none, o, o + a g] */
static const rows_fn rows_variants[2][2][2][3] = {
    {{{rows_00000, rows_00010, rows_00011}, {rows_00100, rows_00110, rows_00111}},
     {{rows_01000, rows_01010, rows_01011}, {rows_01100, rows_01110, rows_01111}}},
    {{{rows_10000, rows_10010, rows_10011}, {rows_10100, rows_10110, rows_10111}},
     {{rows_11000, rows_11010, rows_11011}, {rows_11100, rows_11110, rows_11111}}}};

static void eval_rows_avx512(anet_forces *fw, const double *x, const double *y, const double *fa,
                             const anet_forces_out *out, const rows_block *b)
{
    int o = out->ox == NULL ? 0 : out->gx == NULL ? 1 : 2;
    rows_variants[fa != NULL][out->fx != NULL][out->hx != NULL][o](fw, x, y, fa, out, b);
}

/* ---- The study's Heun step in one pass over the rows ----
 *
 * heun_step's two evaluations, the predictor r* = r + dt F(r) with
 * h = Fe(r)/2 + Fa(r), then the corrector r1 = r + dt h + (dt/2) Fe(r*),
 * fused: the corrector of row j-1 runs right after the predictor of row j,
 * the last row it needs. r* and h then live in a ring of three rows
 * instead of full arrays, and a node-step moves about 56 bytes instead of
 * 136. Each row's arithmetic is row_pass's, so the positions have the same
 * bits as the two evaluations give. */

typedef struct {
    anet_forces *fw;
    double *x, *y;
    const double *fa;
    double dt;
} heun_job;

/* Ring slot of row j: r*_x, r*_y, h_x, h_y (what 0 .. 3). */
static inline double *ring_row(const rows_block *b, int cols, int j, int what)
{
    return b->ring + ((size_t)((j % 3) * 4 + what)) * cols;
}

/* Row j's positions as block b may read them: its own rows, or the copies
 * of the rows beyond (made before any block writes). */
static inline const double *pos_row(const rows_block *b, const double *v, int cols, int j, int y)
{
    if (j >= b->j0 && j < b->j1)
        return v + (size_t)j * cols;
    if (j == b->j0 - 1 && b->lo_x != NULL)
        return y ? b->lo_y : b->lo_x;
    if (j == b->j0 - 2 && b->lo2_x != NULL)
        return y ? b->lo2_y : b->lo2_x;
    if (j == b->j1 && b->hi_x != NULL)
        return y ? b->hi_y : b->hi_x;
    if (j == b->j1 + 1 && b->hi2_x != NULL)
        return y ? b->hi2_y : b->hi2_x;
    return v + (size_t)j * cols; /* one block: the sheet itself */
}

/* The predictor of row j: r* and h into the ring (store), or only its
 * share of row j+1's forces (the pending row) when the row is not the
 * block's to store. */
__attribute__((target("avx512f,avx512vl,fma,bmi2"), always_inline)) static inline void
heun_predict(const heun_job *h, const rows_block *b, int j, int store, const int has_fa)
{
    anet_forces *fw = h->fw;
    const int rows = fw->lat->rows, cols = fw->lat->cols;
    const double *xr = pos_row(b, h->x, cols, j, 0), *yr = pos_row(b, h->y, cols, j, 1);
    const int up = j < rows - 1;
    const double *xu = up ? pos_row(b, h->x, cols, j + 1, 0) : xr;
    const double *yu = up ? pos_row(b, h->y, cols, j + 1, 1) : yr;
    const double *fa = has_fa ? h->fa : NULL;
    anet_forces_out o = {.hx = ring_row(b, cols, j, 2),
                         .hy = ring_row(b, cols, j, 3),
                         .ox = ring_row(b, cols, j, 0),
                         .oy = ring_row(b, cols, j, 1),
                         .bx = xr,
                         .by = yr,
                         .c = h->dt};
#define PRED(s, e, u) row_pass(fw, xr, yr, xu, yu, fa, &o, j, b->pending, has_fa, 0, s, s, 0, e, u)
    if (store) {
        if (up && j % 2 == 0)
            PRED(1, 1, 1);
        else if (up)
            PRED(1, 0, 1);
        else if (j % 2 == 0)
            PRED(1, 1, 0);
        else
            PRED(1, 0, 0);
    } else if (j % 2 == 0) { /* a pending row only: never the sheet's last */
        PRED(0, 1, 1);
    } else {
        PRED(0, 0, 1);
    }
#undef PRED
}

/* The corrector of row j, springs only at r*: x_j = x_j + dt h_j +
 * (dt/2) Fe(r*) (store), or only its pending share for row j+1. */
__attribute__((target("avx512f,avx512vl,fma,bmi2"), always_inline)) static inline void
heun_correct(const heun_job *h, const rows_block *b, int j, int store)
{
    anet_forces *fw = h->fw;
    const int rows = fw->lat->rows, cols = fw->lat->cols;
    const int up = j < rows - 1;
    const double *pxr = ring_row(b, cols, j, 0), *pyr = ring_row(b, cols, j, 1);
    const double *pxu = up ? ring_row(b, cols, j + 1, 0) : pxr;
    const double *pyu = up ? ring_row(b, cols, j + 1, 1) : pyr;
    double *xr = h->x + (size_t)j * cols, *yr = h->y + (size_t)j * cols;
    anet_forces_out o = {.ox = xr,
                         .oy = yr,
                         .bx = xr,
                         .by = yr,
                         .gx = ring_row(b, cols, j, 2),
                         .gy = ring_row(b, cols, j, 3),
                         .a = h->dt,
                         .c = 0.5 * h->dt};
#define CORR(s, e, u)                                                                              \
    row_pass(fw, pxr, pyr, pxu, pyu, NULL, &o, j, b->pending2, 0, 0, 0, s, s, e, u)
    if (store) {
        if (up && j % 2 == 0)
            CORR(1, 1, 1);
        else if (up)
            CORR(1, 0, 1);
        else if (j % 2 == 0)
            CORR(1, 1, 0);
        else
            CORR(1, 0, 0);
    } else if (j % 2 == 0) {
        CORR(0, 1, 1);
    } else {
        CORR(0, 0, 1);
    }
#undef CORR
}

/* Block b's rows. Above row 0 it first builds the pending rows of its
 * first row from the two rows below (their predictor, and the corrector's
 * share of the row below), as the block below computes them. */
__attribute__((target("avx512f,avx512vl,fma,bmi2"), always_inline)) static inline void
heun_body(const heun_job *h, const rows_block *b, const int has_fa)
{
    const int rows = h->fw->lat->rows, j0 = b->j0, j1 = b->j1;
    const size_t pend = (size_t)2 * h->fw->chunks * 32 * sizeof(double);
    memset(b->pending, 0, pend);
    memset(b->pending2, 0, pend);
    if (j0 > 1)
        heun_predict(h, b, j0 - 2, 0, has_fa);
    if (j0 > 0)
        heun_predict(h, b, j0 - 1, 1, has_fa); /* r* of row j0-1, to the ring */
    for (int j = j0; j < j1; j++) {
        heun_predict(h, b, j, 1, has_fa);
        if (j > 0)
            heun_correct(h, b, j - 1, j - 1 >= j0); /* row j0-1: its pending share only */
    }
    if (j1 < rows)
        heun_predict(h, b, j1, 1, has_fa);
    heun_correct(h, b, j1 - 1, 1);
}

__attribute__((target("avx512f,avx512vl,fma,bmi2"))) static void heun_rows_fa(const heun_job *h,
                                                                              const rows_block *b)
{
    heun_body(h, b, 1);
}

__attribute__((target("avx512f,avx512vl,fma,bmi2"))) static void
heun_rows_springs(const heun_job *h, const rows_block *b)
{
    heun_body(h, b, 0);
}

static void heun_block(void *ctx, int index, int n)
{
    (void)n;
    const heun_job *h = ctx;
    const rows_block *b = &h->fw->blocks[index];
    if (h->fa != NULL)
        heun_rows_fa(h, b);
    else
        heun_rows_springs(h, b);
}
#endif

/* Adds a run's slot forces to its nodes a0+k, k0 <= k < k1, of the
 * a0 .. a0+len+off-1 the run touches: node a0+k gets +t(k) (first end of
 * slot k) and -t(k-off) (second end of slot k-off), where t[i] is slot
 * s0 + i. With assign, the nodes are overwritten instead (the first run
 * covers every node, which saves clearing). Each node's sum is formed the
 * same way whatever the range, so a split into ranges gives the same bits. */
ANET_CLONES
static void accumulate(int len, int off, int assign, const double *restrict t, int s0,
                       double *restrict f, int k0, int k1)
{
    const int lo = imin(off, len);
    const int a0 = imax(0, k0), a1 = imin(lo, k1);                     /* first ends only */
    const int b0 = imax(lo, k0), b1 = imin(len, k1);                   /* both */
    const int c0 = imax(imax(len, off), k0), c1 = imin(len + off, k1); /* second ends only */
    const int d0 = imax(len, k0), d1 = imin(off, k1);                  /* neither (off > len) */
    if (assign) {
        for (int k = a0; k < a1; k++)
            f[k] = t[k - s0];
        for (int k = b0; k < b1; k++)
            f[k] = t[k - s0] - t[k - off - s0];
        for (int k = c0; k < c1; k++)
            f[k] = -t[k - off - s0];
        for (int k = d0; k < d1; k++)
            f[k] = 0.0;
    } else {
        for (int k = a0; k < a1; k++)
            f[k] += t[k - s0];
        for (int k = b0; k < b1; k++)
            f[k] += t[k - s0] - t[k - off - s0];
        for (int k = c0; k < c1; k++)
            f[k] -= t[k - off - s0];
    }
}

/* The first run (horizontal, a0 = 0, n-1 slots, off = 1) touches every node;
 * nodes a run does not cover would otherwise keep stale values. */
static int covers_all(const anet_lattice *lat, const anet_run *run)
{
    return run->a0 == 0 && run->len + run->off >= lat->n_nodes;
}

/* The portable kernel on nodes n0 .. n1-1 (a block's rows): F (and, with
 * hx, the split part) run by run. Per run it computes the slots those
 * nodes need into the block's scratch rows, then adds them up. */
static void portable(anet_forces *fw, const rows_block *blk, const double *x, const double *y,
                     const double *fa, double *fx, double *fy, double *hx, double *hy, int n0,
                     int n1)
{
    const anet_lattice *lat = fw->lat;
    if (hx != NULL && fa == NULL) { /* springs only: the split part is half the total */
        portable(fw, blk, x, y, NULL, fx, fy, NULL, NULL, n0, n1);
        for (int i = n0; i < n1; i++) {
            hx[i] = 0.5 * fx[i];
            hy[i] = 0.5 * fy[i];
        }
        return;
    }
    int split = hx != NULL;
    int assign = lat->n_runs > 0 && covers_all(lat, &lat->runs[0]);
    if (!assign) {
        size_t m = (size_t)(n1 - n0) * sizeof *fx;
        memset(fx + n0, 0, m);
        memset(fy + n0, 0, m);
        if (split) {
            memset(hx + n0, 0, m);
            memset(hy + n0, 0, m);
        }
    }
    for (int r = 0; r < lat->n_runs; r++) {
        const anet_run *run = &lat->runs[r];
        /* the run's nodes in the range, k0 <= k < k1, and the slots they need */
        int k0 = imax(0, n0 - run->a0), k1 = imin(run->len + run->off, n1 - run->a0);
        if (k0 >= k1)
            continue;
        int s0 = imax(0, k0 - run->off), s1 = imin(run->len, k1);
        int first = assign && r == 0;
        if (s0 < s1) {
            const double *xa = x + run->a0 + s0, *ya = y + run->a0 + s0;
            const double *km = lat->km + run->s0 + s0, *f = fa ? fa + run->s0 + s0 : NULL;
            bonds_portable(s1 - s0, xa, ya, xa + run->off, ya + run->off, km, f, fw->ls, fw->ils,
                           blk->tx, blk->ty, split ? blk->ux : NULL, split ? blk->uy : NULL);
        }
        accumulate(run->len, run->off, first, blk->tx, s0, fx + run->a0, k0, k1);
        accumulate(run->len, run->off, first, blk->ty, s0, fy + run->a0, k0, k1);
        if (split) {
            accumulate(run->len, run->off, first, blk->ux, s0, hx + run->a0, k0, k1);
            accumulate(run->len, run->off, first, blk->uy, s0, hy + run->a0, k0, k1);
        }
    }
}

void anet_forces_apply(anet_forces *fw, const double *x, const double *y, const double *fa,
                       double *fx, double *fy)
{
    anet_forces_out o = {.fx = fx, .fy = fy};
    anet_forces_eval(fw, x, y, fa, &o);
}

void anet_forces_apply_split(anet_forces *fw, const double *x, const double *y, const double *fa,
                             double *fx, double *fy, double *hx, double *hy)
{
    anet_forces_out o = {.fx = fx, .fy = fy, .hx = hx, .hy = hy};
    anet_forces_eval(fw, x, y, fa, &o);
}

/* o = b + a g + c f over nodes n0 .. n1-1 (portable epilogue) */
static void affine(int n0, int n1, double *o, const double *b, double a, const double *g, double c,
                   const double *f)
{
    if (g != NULL)
        for (int i = n0; i < n1; i++)
            o[i] = b[i] + a * g[i] + c * f[i];
    else
        for (int i = n0; i < n1; i++)
            o[i] = b[i] + c * f[i];
}

/* Copies row j of (x, y) into (cx, cy) when 0 <= j < rows. */
static void copy_row(const anet_lattice *lat, const double *x, const double *y, int j, double *cx,
                     double *cy)
{
    if (j < 0 || j >= lat->rows)
        return;
    const size_t row = (size_t)lat->cols * sizeof(double);
    memcpy(cx, x + (size_t)j * lat->cols, row);
    memcpy(cy, y + (size_t)j * lat->cols, row);
}

/* One evaluation, shared by the team's members. */
typedef struct {
    anet_forces *fw;
    const double *x, *y, *fa;
    const anet_forces_out *out;
    double *fx, *fy; /* portable: where F goes */
    int phase;       /* portable: 0 the forces, 1 the stage's epilogue */
} eval_job;

static void eval_block(void *ctx, int index, int n)
{
    (void)n;
    const eval_job *e = ctx;
    anet_forces *fw = e->fw;
    const rows_block *b = &fw->blocks[index];
#ifdef ANET_HAVE_AVX512
    if (fw->simd) {
        eval_rows_avx512(fw, e->x, e->y, e->fa, e->out, b);
        return;
    }
#endif
    const int cols = fw->lat->cols, n0 = b->j0 * cols, n1 = b->j1 * cols;
    const anet_forces_out *out = e->out;
    if (e->phase == 0)
        portable(fw, b, e->x, e->y, e->fa, e->fx, e->fy, out->hx, out->hy, n0, n1);
    if (out->ox != NULL && (e->phase == 1 || fw->threads == 1)) {
        affine(n0, n1, out->ox, out->bx, out->a, out->gx, out->c, e->fx);
        affine(n0, n1, out->oy, out->by, out->a, out->gy, out->c, e->fy);
    }
}

void anet_forces_eval(anet_forces *fw, const double *x, const double *y, const double *fa,
                      const anet_forces_out *out)
{
    eval_job e = {.fw = fw, .x = x, .y = y, .fa = fa, .out = out};
    e.fx = out->fx ? out->fx : fw->node[0];
    e.fy = out->fy ? out->fy : fw->node[1];
    if (fw->threads == 1) {
        eval_block(&e, 0, 1);
        return;
    }
    if (fw->simd) {
        /* the rows each block reads beyond its own, as they are before any
         * block writes */
        for (int t = 0; t < fw->threads; t++) {
            rows_block *b = &fw->blocks[t];
            copy_row(fw->lat, x, y, b->j0 - 1, b->lo_x, b->lo_y);
            copy_row(fw->lat, x, y, b->j1, b->hi_x, b->hi_y);
        }
        anet_team_run(fw->team, eval_block, &e);
        return;
    }
    /* portable: every block's forces, then (once all have read the
     * positions) the stage's outputs */
    anet_team_run(fw->team, eval_block, &e);
    if (out->ox != NULL) {
        e.phase = 1;
        anet_team_run(fw->team, eval_block, &e);
    }
}

int anet_forces_heun(anet_forces *fw, double *x, double *y, const double *fa, double dt)
{
#ifdef ANET_HAVE_AVX512
    if (!fw->fused)
        return 0;
    heun_job h = {fw, x, y, fa, dt};
    if (fw->threads == 1) {
        heun_block(&h, 0, 1);
        return 1;
    }
    for (int t = 0; t < fw->threads; t++) {
        rows_block *b = &fw->blocks[t];
        copy_row(fw->lat, x, y, b->j0 - 2, b->lo2_x, b->lo2_y);
        copy_row(fw->lat, x, y, b->j0 - 1, b->lo_x, b->lo_y);
        copy_row(fw->lat, x, y, b->j1, b->hi_x, b->hi_y);
        copy_row(fw->lat, x, y, b->j1 + 1, b->hi2_x, b->hi2_y);
    }
    anet_team_run(fw->team, heun_block, &h);
    return 1;
#else
    (void)fw, (void)x, (void)y, (void)fa, (void)dt;
    return 0;
#endif
}

void anet_forces_apply_reference(const anet_lattice *lat, const double *x, const double *y,
                                 const double *fa, double cutoff, double *fx, double *fy)
{
    memset(fx, 0, (size_t)lat->n_nodes * sizeof *fx);
    memset(fy, 0, (size_t)lat->n_nodes * sizeof *fy);
    for (int s = 0; s < lat->n_slots; s++) {
        if (!lat->slot_kept[s])
            continue;
        int a = lat->slot_a[s], b = lat->slot_b[s];
        double dx = x[b] - x[a], dy = y[b] - y[a];
        double r2 = dx * dx + dy * dy, l = sqrt(r2);
        if (r2 <= ANET_BOND_TINY2) { /* no direction: the spring's K d (bond.h) */
            fx[a] += lat->km[s] * dx, fy[a] += lat->km[s] * dy;
            fx[b] -= lat->km[s] * dx, fy[b] -= lat->km[s] * dy;
            continue;
        }
        double t = lat->km[s] * (l - 1.0) + (fa ? fa[s] * anet_active_s(l, cutoff) : 0.0);
        double ux = dx / l, uy = dy / l;
        fx[a] += t * ux, fy[a] += t * uy;
        fx[b] -= t * ux, fy[b] -= t * uy;
    }
}
