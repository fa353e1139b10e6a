#include "sim/stepper.h"

#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>

#include "core/status.h"
#include "sim/hessian.h"
#include "sim/stability.h"

/* The generic part every type shares; a type's own fields are in its state
 * (rkc_state, be_state, ode_state, fire_state below). */
struct anet_stepper {
    const anet_stepper_type *type;
    void *state; /* what type->alloc made; NULL without */
    anet_forces *forces;
    int n;                   /* nodes */
    double **s;              /* n_scratch arrays of n doubles */
    long force_evals;        /* evaluations done so far */
    long eval_budget;        /* anet_stepper_set_eval_budget; 0: no limit */
    const anet_lattice *lat; /* the network, and the forces' cutoff (rkc's bound) */
    double cutoff;
};

/* Every stage goes through anet_forces_eval, which writes the stage's new
 * positions itself (o = b + a g + c F), so no stage needs a separate pass
 * over the nodes (except RK4's running sum). */

static int euler_step(anet_stepper *st, void *state, const double *fa, double dt, double *x,
                      double *y)
{
    (void)state;
    anet_forces_out o = {.ox = x, .oy = y, .bx = x, .by = y, .c = dt};
    anet_forces_eval(st->forces, x, y, fa, &o);
    st->force_evals++;
    return ANET_OK;
}

/* The study's scheme: the active force is evaluated once, at r_k:
 * r* = r + dt F(r), h = Fe(r)/2 + Fa(r), r1 = r + dt h + (dt/2) Fe(r*). */
static int heun_step(anet_stepper *st, void *state, const double *fa, double dt, double *x,
                     double *y)
{
    (void)state;
    st->force_evals += 2;
    if (anet_forces_heun(st->forces, x, y, fa, dt))
        return ANET_OK;
    double *hx = st->s[0], *hy = st->s[1], *px = st->s[2], *py = st->s[3];
    anet_forces_out o1 = {.hx = hx, .hy = hy, .ox = px, .oy = py, .bx = x, .by = y, .c = dt};
    anet_forces_eval(st->forces, x, y, fa, &o1);
    anet_forces_out o2 = {
        .ox = x, .oy = y, .bx = x, .by = y, .gx = hx, .gy = hy, .a = dt, .c = 0.5 * dt};
    anet_forces_eval(st->forces, px, py, NULL, &o2); /* springs only at r* */
    return ANET_OK;
}

/* r* = r + dt F(r), r1 = r + (dt/2) F(r) + (dt/2) F(r*) */
static int heun_full_step(anet_stepper *st, void *state, const double *fa, double dt, double *x,
                          double *y)
{
    (void)state;
    double *kx = st->s[0], *ky = st->s[1], *px = st->s[2], *py = st->s[3];
    anet_forces_out o1 = {.fx = kx, .fy = ky, .ox = px, .oy = py, .bx = x, .by = y, .c = dt};
    anet_forces_eval(st->forces, x, y, fa, &o1);
    anet_forces_out o2 = {
        .ox = x, .oy = y, .bx = x, .by = y, .gx = kx, .gy = ky, .a = 0.5 * dt, .c = 0.5 * dt};
    anet_forces_eval(st->forces, px, py, fa, &o2);
    st->force_evals += 2;
    return ANET_OK;
}

/* classical RK4; a = k1 + 2 k2 + 2 k3 accumulates, r1 = r + (dt/6) (a + k4) */
static int rk4_step(anet_stepper *st, void *state, const double *fa, double dt, double *x,
                    double *y)
{
    (void)state;
    int n = st->n;
    double *ax = st->s[0], *ay = st->s[1], *tx = st->s[2], *ty = st->s[3];
    double *kx = st->s[4], *ky = st->s[5];
    anet_forces_out o = {.fx = ax, .fy = ay, .ox = tx, .oy = ty, .bx = x, .by = y, .c = 0.5 * dt};
    anet_forces_eval(st->forces, x, y, fa, &o);
    const double c[2] = {0.5 * dt, dt};
    for (int s = 0; s < 2; s++) {
        anet_forces_out os = {.fx = kx, .fy = ky, .ox = tx, .oy = ty, .bx = x, .by = y, .c = c[s]};
        anet_forces_eval(st->forces, tx, ty, fa, &os);
        for (int i = 0; i < n; i++) {
            ax[i] += 2.0 * kx[i];
            ay[i] += 2.0 * ky[i];
        }
    }
    anet_forces_out o4 = {
        .ox = x, .oy = y, .bx = x, .by = y, .gx = ax, .gy = ay, .a = dt / 6.0, .c = dt / 6.0};
    anet_forces_eval(st->forces, tx, ty, fa, &o4);
    st->force_evals += 4;
    return ANET_OK;
}

/* ---- rkc --------------------------------------------------------------- */

/* Damping of the Chebyshev stability polynomial: shrinks the interval by
 * about 2 epsilon / 15 and keeps |P_s| <= 1 - epsilon/... away from zero
 * inside it, so stiff modes are damped rather than just bounded. */
#define RKC_EPS (2.0 / 13.0)

/* T_j(w0), T_j'(w0), T_j''(w0) for j = 0..s into t, t1, t2 (s + 1 each). */
static void chebyshev(int s, double w0, double *t, double *t1, double *t2)
{
    t[0] = 1.0, t1[0] = 0.0, t2[0] = 0.0;
    t[1] = w0, t1[1] = 1.0, t2[1] = 0.0;
    for (int j = 2; j <= s; j++) {
        t[j] = 2.0 * w0 * t[j - 1] - t[j - 2];
        t1[j] = 2.0 * t[j - 1] + 2.0 * w0 * t1[j - 1] - t1[j - 2];
        t2[j] = 4.0 * t1[j - 1] + 2.0 * w0 * t2[j - 1] - t2[j - 2];
    }
}

double anet_rkc_beta(int s)
{
    if (s < 2)
        return 2.0; /* one stage is forward Euler */
    double t[ANET_RKC_MAX_STAGES + 1], t1[ANET_RKC_MAX_STAGES + 1], t2[ANET_RKC_MAX_STAGES + 1];
    double w0 = 1.0 + RKC_EPS / ((double)s * s);
    chebyshev(s, w0, t, t1, t2);
    double w1 = t1[s] / t2[s];
    return (1.0 + w0) / w1;
}

int anet_rkc_stages(double h_rho)
{
    /* beta grows as about 0.653 s^2: start from that guess and adjust */
    int s = (int)ceil(sqrt(h_rho / 0.65));
    if (s < 2)
        s = 2;
    if (s > ANET_RKC_MAX_STAGES)
        return ANET_RKC_MAX_STAGES;
    while (s > 2 && anet_rkc_beta(s - 1) >= h_rho)
        s--;
    while (s < ANET_RKC_MAX_STAGES && anet_rkc_beta(s) < h_rho)
        s++;
    return s;
}

typedef struct {
    int stages; /* of the last step */
    double rho; /* the spectral-radius bound of the last step */
} rkc_state;

static void *rkc_alloc(const anet_lattice *lat, const anet_stepper_desc *desc)
{
    (void)lat;
    (void)desc;
    return calloc(1, sizeof(rkc_state));
}

static void rkc_counters(const void *state, anet_stepper_counters *c)
{
    const rkc_state *r = state;
    c->rkc_stages = r->stages;
    c->rkc_rho = r->rho;
}

/* One damped RKC2 step of s stages (Verwer, Sommeijer and Hundsdorfer 2004,
 * eq. 2.1):
 *   Y0 = r,  Y1 = Y0 + mt1 dt F(Y0),
 *   Yj = (1 - mu_j - nu_j) Y0 + mu_j Y(j-1) + nu_j Y(j-2)
 *        + mt_j dt F(Y(j-1)) + gt_j dt F(Y0),   j = 2..s,   r1 = Ys,
 * with w0 = 1 + eps/s^2, w1 = T_s'(w0)/T_s''(w0), b_j = T_j''/T_j'^2
 * (b0 = b1 = b2), a_j = 1 - b_j T_j, mt1 = b1 w1, mu_j = 2 w0 b_j/b(j-1),
 * nu_j = -b_j/b(j-2), mt_j = 2 w1 b_j/b(j-1), gt_j = -a(j-1) mt_j.
 * Each stage is one fused force evaluation: the part of Yj not involving
 * F(Y(j-1)) is built in the buffer of Y(j-2) (no longer needed), then
 * anet_forces_eval adds mu_j Y(j-1) + mt_j dt F(Y(j-1)) into it. */
static int rkc_step(anet_stepper *st, void *state, const double *fa, double dt, double *x,
                    double *y)
{
    int n = st->n;
    double *f0x = st->s[0], *f0y = st->s[1];
    double *bx[3] = {st->s[2], st->s[4], st->s[6]}, *by[3] = {st->s[3], st->s[5], st->s[7]};
    rkc_state *rs = state;
    rs->rho = anet_hessian_gershgorin(st->lat, x, y, fa, st->cutoff, st->s[8]);
    int s = anet_rkc_stages(dt * rs->rho);
    rs->stages = s;

    double t[ANET_RKC_MAX_STAGES + 1], t1[ANET_RKC_MAX_STAGES + 1], t2[ANET_RKC_MAX_STAGES + 1];
    double w0 = 1.0 + RKC_EPS / ((double)s * s);
    chebyshev(s, w0, t, t1, t2);
    double w1 = t1[s] / t2[s];
    /* b_j for j >= 2; b0 = b1 = b2 */
#define RKC_B(j) (t2[(j) < 2 ? 2 : (j)] / (t1[(j) < 2 ? 2 : (j)] * t1[(j) < 2 ? 2 : (j)]))
#define RKC_A(j) (1.0 - RKC_B(j) * t[j])

    /* Y1 into buffer 1 (Y0 is r itself, kept in x, y until the last stage) */
    int im2 = 0, im1 = 1, ij = 2; /* buffers of Y(j-2), Y(j-1), Yj */
    anet_forces_out o1 = {.fx = f0x,
                          .fy = f0y,
                          .ox = bx[im1],
                          .oy = by[im1],
                          .bx = x,
                          .by = y,
                          .c = RKC_B(1) * w1 * dt};
    anet_forces_eval(st->forces, x, y, fa, &o1);
    const double *ym2x = x, *ym2y = y; /* Y(j-2): Y0 for j = 2 */
    for (int j = 2; j <= s; j++) {
        double bj = RKC_B(j), bj1 = RKC_B(j - 1), bj2 = RKC_B(j - 2);
        double mu = 2.0 * w0 * bj / bj1, nu = -bj / bj2;
        double mt = 2.0 * w1 * bj / bj1, gt = -RKC_A(j - 1) * mt;
        /* the last stage lands in r itself: Y0 is not needed after it */
        double *ox = j == s ? x : bx[ij], *oy = j == s ? y : by[ij];
        for (int i = 0; i < n; i++) {
            ox[i] = (1.0 - mu - nu) * x[i] + nu * ym2x[i] + gt * dt * f0x[i];
            oy[i] = (1.0 - mu - nu) * y[i] + nu * ym2y[i] + gt * dt * f0y[i];
        }
        anet_forces_out o = {.ox = ox,
                             .oy = oy,
                             .bx = ox,
                             .by = oy,
                             .gx = bx[im1],
                             .gy = by[im1],
                             .a = mu,
                             .c = mt * dt};
        anet_forces_eval(st->forces, bx[im1], by[im1], fa, &o);
        ym2x = bx[im1];
        ym2y = by[im1];
        int free_buf = im2;
        im2 = im1;
        im1 = ij;
        ij = free_buf;
    }
#undef RKC_A
#undef RKC_B
    st->force_evals += s;
    return ANET_OK;
}

/* ---- backward-euler: Newton-CG, matrix-free ------------------------------ */

#define BE_MAX_NEWTON 30
#define BE_MAX_CG     500
#define BE_TOL        1e-10 /* Newton stops when |r - r0 - dt F(r)| < this (b), max norm */

static double dot2(const double *a, const double *b, size_t n)
{
    double s = 0.0;
    for (size_t i = 0; i < n; i++)
        s += a[i] * b[i];
    return s;
}

typedef struct {
    double *work;               /* 5 interleaved vectors of 2 n doubles */
    int newton_iters, cg_iters; /* of the last step */
} be_state;

static void be_free(void *state)
{
    be_state *b = state;
    if (b == NULL)
        return;
    free(b->work);
    free(b);
}

static void *be_alloc(const anet_lattice *lat, const anet_stepper_desc *desc)
{
    (void)desc;
    be_state *b = calloc(1, sizeof *b);
    if (b == NULL)
        return NULL;
    if ((b->work = calloc(10 * (size_t)lat->n_nodes, sizeof(double))) == NULL) {
        be_free(b);
        return NULL;
    }
    return b;
}

static void be_counters(const void *state, anet_stepper_counters *c)
{
    const be_state *b = state;
    c->newton_iters = b->newton_iters;
    c->cg_iters = b->cg_iters;
}

/* dt-scaled Phi: dt E(r) + |r - r0|^2 / 2, whose gradient is
 * G = r - r0 - dt F(r) and Hessian I + dt H(r). */
static double be_phi(const anet_stepper *st, const double *fa, double dt, const double *x,
                     const double *y, const double *x0, const double *y0)
{
    double d2 = 0.0;
    for (int i = 0; i < st->n; i++)
        d2 += (x[i] - x0[i]) * (x[i] - x0[i]) + (y[i] - y0[i]) * (y[i] - y0[i]);
    return dt * anet_frozen_energy(st->lat, x, y, fa, st->cutoff) + 0.5 * d2;
}

/* Solves (I + dt H) d = b by conjugate gradients from d = 0 to the
 * relative residual eta, stopping at a direction of non-positive curvature
 * (then d so far, or b itself if that happens first: still a descent
 * direction of Phi). Vectors interleaved, length 2n. Returns iterations. */
static int be_cg(anet_stepper *st, const double *fa, double dt, const double *x, const double *y,
                 const double *b, double eta, double *d, double *r, double *p, double *ap)
{
    size_t n2 = 2 * (size_t)st->n;
    memset(d, 0, n2 * sizeof *d);
    memcpy(r, b, n2 * sizeof *r);
    memcpy(p, b, n2 * sizeof *p);
    double rr = dot2(r, r, n2), stop = eta * eta * rr;
    int k = 0;
    for (; k < BE_MAX_CG && rr > stop; k++) {
        anet_hessian_apply(st->lat, x, y, fa, st->cutoff, p, ap);
        for (size_t i = 0; i < n2; i++)
            ap[i] = p[i] + dt * ap[i];
        double pap = dot2(p, ap, n2);
        if (!(pap > 0.0)) {
            if (k == 0)
                memcpy(d, b, n2 * sizeof *d);
            break;
        }
        double a = rr / pap;
        for (size_t i = 0; i < n2; i++) {
            d[i] += a * p[i];
            r[i] -= a * ap[i];
        }
        double rr1 = dot2(r, r, n2);
        for (size_t i = 0; i < n2; i++)
            p[i] = r[i] + (rr1 / rr) * p[i];
        rr = rr1;
    }
    return k;
}

static int be_step(anet_stepper *st, void *state, const double *fa, double dt, double *x, double *y)
{
    int n = st->n;
    size_t n2 = 2 * (size_t)n;
    double *x0 = st->s[0], *y0 = st->s[1], *fx = st->s[2], *fy = st->s[3];
    double *tx = st->s[4], *ty = st->s[5];
    be_state *bs = state;
    double *b = bs->work, *d = b + n2, *r = d + n2, *p = r + n2, *ap = p + n2;
    memcpy(x0, x, (size_t)n * sizeof *x0);
    memcpy(y0, y, (size_t)n * sizeof *y0);
    bs->newton_iters = bs->cg_iters = 0;
    for (int it = 0; it < BE_MAX_NEWTON; it++) {
        anet_forces_out o = {.fx = fx, .fy = fy};
        anet_forces_eval(st->forces, x, y, fa, &o);
        st->force_evals++;
        double gmax = 0.0;
        for (int i = 0; i < n; i++) { /* b = -G */
            b[2 * i] = -(x[i] - x0[i] - dt * fx[i]);
            b[2 * i + 1] = -(y[i] - y0[i] - dt * fy[i]);
            gmax = fmax(gmax, fmax(fabs(b[2 * i]), fabs(b[2 * i + 1])));
        }
        if (gmax < BE_TOL)
            break;
        bs->newton_iters++;
        /* inexact Newton: the linear solve only as good as the step needs */
        double eta = fmin(0.5, sqrt(gmax));
        int k = be_cg(st, fa, dt, x, y, b, eta, d, r, p, ap);
        bs->cg_iters += k;
        st->force_evals += k; /* a Hessian-vector product costs about a force evaluation */
        /* backtracking on Phi, Armijo with c = 1e-4; grad Phi . d = -b . d */
        double phi0 = be_phi(st, fa, dt, x, y, x0, y0), slope = -dot2(b, d, n2), s = 1.0;
        for (int ls = 0; ls < 40; ls++, s *= 0.5) {
            for (int i = 0; i < n; i++) {
                tx[i] = x[i] + s * d[2 * i];
                ty[i] = y[i] + s * d[2 * i + 1];
            }
            if (be_phi(st, fa, dt, tx, ty, x0, y0) <= phi0 + 1e-4 * s * slope)
                break;
        }
        memcpy(x, tx, (size_t)n * sizeof *x);
        memcpy(y, ty, (size_t)n * sizeof *y);
    }
    return ANET_OK;
}

/* ---- adaptive: GSL's embedded Runge-Kutta ---------------------------------- */

#define ADAPTIVE_TOL 1e-6 /* the tolerance without a desc's */

typedef struct {
    gsl_odeiv2_step *step;
    gsl_odeiv2_control *control; /* to the desc's tolerance, made at alloc */
    gsl_odeiv2_evolve *evolve;
    double *y;                    /* 2 n: x then y */
    int n;                        /* nodes */
    double h;                     /* the last step size, kept across intervals */
    const double *fa;             /* the active forces of the piece being integrated */
    anet_stepper *st;             /* the stepper of the interval being integrated */
    long ode_steps, ode_failures; /* steps taken, and intervals it could not finish */
} ode_state;

static int ode_rhs(double t, const double y[], double dydt[], void *params)
{
    (void)t;
    ode_state *o = params;
    int n = o->n;
    anet_forces_out out = {.fx = dydt, .fy = dydt + n};
    anet_forces_eval(o->st->forces, y, y + n, o->fa, &out);
    o->st->force_evals++;
    return GSL_SUCCESS;
}

static void ode_free(void *state)
{
    ode_state *o = state;
    if (o == NULL)
        return;
    if (o->evolve != NULL)
        gsl_odeiv2_evolve_free(o->evolve);
    if (o->control != NULL)
        gsl_odeiv2_control_free(o->control);
    if (o->step != NULL)
        gsl_odeiv2_step_free(o->step);
    free(o->y);
    free(o);
}

static void *ode_alloc(const anet_lattice *lat, const anet_stepper_desc *desc)
{
    ode_state *o = calloc(1, sizeof *o);
    if (o == NULL)
        return NULL;
    o->n = lat->n_nodes;
    size_t dim = 2 * (size_t)o->n;
    double tol = desc->tolerance > 0.0 ? desc->tolerance : ADAPTIVE_TOL;
    o->step = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rkck, dim);
    o->control = gsl_odeiv2_control_standard_new(tol, 0.0, 1.0, 0.0);
    o->evolve = gsl_odeiv2_evolve_alloc(dim);
    o->y = malloc(dim * sizeof *o->y);
    if (o->step == NULL || o->control == NULL || o->evolve == NULL || o->y == NULL) {
        ode_free(o);
        return NULL;
    }
    return o;
}

static void ode_counters(const void *state, anet_stepper_counters *c)
{
    const ode_state *o = state;
    c->ode_steps = o->ode_steps;
    c->ode_failures = o->ode_failures;
}

/* Across one interval dt: evolve in GSL's adaptive steps, ending exactly at
 * dt (gsl_odeiv2_evolve_apply never steps past its end). An interval it
 * cannot finish (a step size underflow: the method is beyond its means; or
 * the evaluation budget spent) leaves non-finite positions and returns
 * ANET_ENUMERIC. */
static int adaptive_step(anet_stepper *st, void *state, const double *fa, double dt, double *x,
                         double *y)
{
    ode_state *o = state;
    int n = o->n;
    o->st = st;
    o->fa = fa;
    memcpy(o->y, x, (size_t)n * sizeof *x);
    memcpy(o->y + n, y, (size_t)n * sizeof *y);
    gsl_odeiv2_system sys = {ode_rhs, NULL, 2 * (size_t)n, o};
    double t = 0.0;
    if (!(o->h > 0.0) || o->h > dt)
        o->h = dt;
    gsl_odeiv2_evolve_reset(o->evolve);
    while (t < dt) {
        int status =
            gsl_odeiv2_evolve_apply(o->evolve, o->control, o->step, &sys, &t, dt, &o->h, o->y);
        if (status != GSL_SUCCESS || (st->eval_budget > 0 && st->force_evals > st->eval_budget)) {
            o->ode_failures++;
            for (int i = 0; i < n; i++)
                x[i] = y[i] = NAN;
            return ANET_ENUMERIC;
        }
        o->ode_steps++;
    }
    memcpy(x, o->y, (size_t)n * sizeof *x);
    memcpy(y, o->y + n, (size_t)n * sizeof *y);
    return ANET_OK;
}

/* ---- relax: FIRE ------------------------------------------------------- */

/* FIRE's constants, as Bitzek et al. (2006) give them. */
#define FIRE_N_MIN   5
#define FIRE_F_INC   1.1
#define FIRE_F_DEC   0.5
#define FIRE_ALPHA0  0.1
#define FIRE_F_ALPHA 0.99

typedef struct {
    double dt, dt_max, alpha; /* FIRE's step, its cap (0: not yet set), its mixing */
    int positive;             /* steps since the power was last <= 0 */
} fire_state;

static void *fire_alloc(const anet_lattice *lat, const anet_stepper_desc *desc)
{
    (void)lat;
    (void)desc;
    return calloc(1, sizeof(fire_state));
}

/* One FIRE iteration: F = F(r); P = F.v; v mixed towards F's direction,
 * v = (1 - alpha) v + alpha |v| F/|F|; after N_MIN steps of P > 0 the step
 * grows (x F_INC, up to dt_max) and alpha shrinks, at P <= 0 the step halves,
 * alpha resets and v stops; then a semi-implicit Euler step of unit masses,
 * v += h F, r += h v. The step starts at the scene's dt (at most dt_max)
 * and is capped at dt_max = 1 / sqrt(rho), rho the Gershgorin bound on the
 * largest eigenvalue at the first step: half the leapfrog limit 2 / sqrt(rho). */
static int relax_step(anet_stepper *st, void *state, const double *fa, double dt, double *x,
                      double *y)
{
    fire_state *fs = state;
    int n = st->n;
    double *vx = st->s[0], *vy = st->s[1], *fx = st->s[2], *fy = st->s[3];
    if (fs->dt_max == 0.0) {
        double rho = anet_hessian_gershgorin(st->lat, x, y, fa, st->cutoff, st->s[4]);
        fs->dt_max = rho > 0.0 ? 1.0 / sqrt(rho) : dt;
        fs->dt = dt < fs->dt_max ? dt : fs->dt_max;
        fs->alpha = FIRE_ALPHA0;
        fs->positive = 0;
    }
    anet_forces_out o = {.fx = fx, .fy = fy};
    anet_forces_eval(st->forces, x, y, fa, &o);
    st->force_evals++;
    double p = 0.0, vv = 0.0, ff = 0.0;
    for (int i = 0; i < n; i++) {
        p += fx[i] * vx[i] + fy[i] * vy[i];
        vv += vx[i] * vx[i] + vy[i] * vy[i];
        ff += fx[i] * fx[i] + fy[i] * fy[i];
    }
    double a = fs->alpha, mix = ff > 0.0 ? a * sqrt(vv / ff) : 0.0;
    for (int i = 0; i < n; i++) {
        vx[i] = (1.0 - a) * vx[i] + mix * fx[i];
        vy[i] = (1.0 - a) * vy[i] + mix * fy[i];
    }
    if (p > 0.0) {
        if (++fs->positive > FIRE_N_MIN) {
            fs->dt = fmin(fs->dt * FIRE_F_INC, fs->dt_max);
            fs->alpha *= FIRE_F_ALPHA;
        }
    } else {
        fs->positive = 0;
        fs->dt *= FIRE_F_DEC;
        fs->alpha = FIRE_ALPHA0;
        memset(vx, 0, (size_t)n * sizeof *vx);
        memset(vy, 0, (size_t)n * sizeof *vy);
    }
    double h = fs->dt;
    for (int i = 0; i < n; i++) {
        vx[i] += h * fx[i];
        vy[i] += h * fy[i];
        x[i] += h * vx[i];
        y[i] += h * vy[i];
    }
    return ANET_OK;
}

/* ---- checkpoints of the types' own state -------------------------------- */

static void rkc_save(const anet_stepper *st, const void *state, anet_blob *b)
{
    (void)st;
    const rkc_state *r = state;
    anet_blob_u32(b, (uint32_t)r->stages);
    anet_blob_f64(b, r->rho);
}

static int rkc_restore(anet_stepper *st, void *state, anet_blob_in *in)
{
    (void)st;
    rkc_state *r = state;
    uint32_t stages = anet_blob_get_u32(in);
    r->rho = anet_blob_get_f64(in);
    r->stages = stages <= ANET_RKC_MAX_STAGES ? (int)stages : 0;
    return stages > ANET_RKC_MAX_STAGES || !(r->rho >= 0.0);
}

static void be_save(const anet_stepper *st, const void *state, anet_blob *b)
{
    (void)st;
    const be_state *s = state;
    anet_blob_u32(b, (uint32_t)s->newton_iters);
    anet_blob_u32(b, (uint32_t)s->cg_iters);
}

static int be_restore(anet_stepper *st, void *state, anet_blob_in *in)
{
    (void)st;
    be_state *s = state;
    uint32_t newton = anet_blob_get_u32(in), cg = anet_blob_get_u32(in);
    s->newton_iters = newton <= BE_MAX_NEWTON ? (int)newton : 0;
    s->cg_iters = cg <= (uint32_t)BE_MAX_NEWTON * BE_MAX_CG ? (int)cg : 0;
    return newton > BE_MAX_NEWTON || cg > (uint32_t)BE_MAX_NEWTON * BE_MAX_CG;
}

static void ode_save(const anet_stepper *st, const void *state, anet_blob *b)
{
    (void)st;
    const ode_state *o = state;
    anet_blob_f64(b, o->h);
    anet_blob_i64(b, o->ode_steps);
    anet_blob_i64(b, o->ode_failures);
}

static int ode_restore(anet_stepper *st, void *state, anet_blob_in *in)
{
    (void)st;
    ode_state *o = state;
    o->h = anet_blob_get_f64(in);
    int64_t steps = anet_blob_get_i64(in), failures = anet_blob_get_i64(in);
    o->ode_steps = steps >= 0 ? (long)steps : 0;
    o->ode_failures = failures >= 0 ? (long)failures : 0;
    return !(o->h >= 0.0 && o->h < INFINITY) || steps < 0 || failures < 0;
}

/* FIRE's state and its velocities (scratch 0 and 1, kept from step to step) */
static void fire_save(const anet_stepper *st, const void *state, anet_blob *b)
{
    const fire_state *fs = state;
    anet_blob_f64(b, fs->dt);
    anet_blob_f64(b, fs->dt_max);
    anet_blob_f64(b, fs->alpha);
    anet_blob_u32(b, (uint32_t)fs->positive);
    anet_blob_f64s(b, st->s[0], (size_t)st->n);
    anet_blob_f64s(b, st->s[1], (size_t)st->n);
}

static int fire_restore(anet_stepper *st, void *state, anet_blob_in *in)
{
    fire_state *fs = state;
    fs->dt = anet_blob_get_f64(in);
    fs->dt_max = anet_blob_get_f64(in);
    fs->alpha = anet_blob_get_f64(in);
    uint32_t positive = anet_blob_get_u32(in);
    fs->positive = positive <= INT32_MAX ? (int)positive : 0;
    anet_blob_get_f64s(in, st->s[0], (size_t)st->n);
    anet_blob_get_f64s(in, st->s[1], (size_t)st->n);
    int bad = !(fs->dt >= 0.0 && fs->dt < INFINITY && fs->dt_max >= 0.0 && fs->dt_max < INFINITY &&
                fs->alpha >= 0.0 && fs->alpha <= 1.0) ||
              positive > INT32_MAX;
    for (int i = 0; i < st->n && !bad; i++)
        bad = !isfinite(st->s[0][i]) || !isfinite(st->s[1][i]);
    return bad;
}

static const anet_stepper_type euler_type = {
    .name = "euler",
    .description = "forward Euler, first order",
    .force_evals = 1,
    .order = 1,
    .n_scratch = 2,
    .stability = ANET_STABILITY_EULER,
    .step = euler_step,
};

static const anet_stepper_type heun_type = {
    .name = "heun",
    .description =
        "the study's Heun predictor-corrector: active force evaluated once per step, only the "
        "spring force averaged (second order for springs alone, first order once ON active links "
        "rotate)",
    .force_evals = 2,
    .order = 2,
    .n_scratch = 4,
    .stability = ANET_STABILITY_HEUN,
    .step = heun_step,
};

static const anet_stepper_type heun_full_type = {
    .name = "heun-full",
    .description = "textbook Heun (explicit trapezoid): both stages see all forces, second order",
    .force_evals = 2,
    .order = 2,
    .n_scratch = 4,
    .stability = ANET_STABILITY_HEUN,
    .step = heun_full_step,
};

static const anet_stepper_type rk4_type = {
    .name = "rk4",
    .description = "classical Runge-Kutta, fourth order",
    .force_evals = 4,
    .order = 4,
    .n_scratch = 6,
    .stability = ANET_STABILITY_RK4,
    .step = rk4_step,
};

static const anet_stepper_type rkc_type = {
    .name = "rkc",
    .description =
        "Runge-Kutta-Chebyshev, second order, damped: as many stages as dt times the spectral "
        "radius (bounded each step) needs, stable far beyond the other methods' step limits",
    .force_evals = 0,
    .order = 2,
    .n_scratch = 9,
    .stability = 0.0,
    .alloc = rkc_alloc,
    .free = free,
    .step = rkc_step,
    .counters = rkc_counters,
    .save = rkc_save,
    .restore = rkc_restore,
};

static const anet_stepper_type backward_euler_type = {
    .name = "backward-euler",
    .description =
        "implicit backward Euler, first order, L-stable (stable at any dt): Newton's method with "
        "matrix-free conjugate gradients on I + dt H",
    .force_evals = 0,
    .order = 1,
    .n_scratch = 6,
    .stability = 0.0,
    .alloc = be_alloc,
    .free = be_free,
    .step = be_step,
    .counters = be_counters,
    .save = be_save,
    .restore = be_restore,
};

static const anet_stepper_type adaptive_type = {
    .name = "adaptive",
    .description =
        "embedded Runge-Kutta with error control (GSL's Cash-Karp 4(5)) to dynamics.tolerance, "
        "stepping exactly onto the switching times of events switching",
    .force_evals = 0,
    .order = 5,
    .n_scratch = 0,
    .stability = 0.0,
    .stops_on_switches = 1,
    .alloc = ode_alloc,
    .free = ode_free,
    .step = adaptive_step,
    .counters = ode_counters,
    .save = ode_save,
    .restore = ode_restore,
};

static const anet_stepper_type relax_type = {
    .name = "relax",
    .description =
        "FIRE descent to the minimum of the frozen-state (mean-field) energy, one iteration per "
        "step: steady states only, its time has no meaning",
    .force_evals = 1,
    .order = 0,
    .n_scratch = 5,
    .stability = 0.0,
    .alloc = fire_alloc,
    .free = free,
    .step = relax_step,
    .save = fire_save,
    .restore = fire_restore,
};

static const anet_stepper_type *const all_types[] = {
    &euler_type,          &heun_type,     &heun_full_type, &rk4_type, &rkc_type,
    &backward_euler_type, &adaptive_type, &relax_type,     NULL};

const anet_stepper_type *const *anet_stepper_types(void)
{
    return all_types;
}

const anet_stepper_type *anet_stepper_lookup(const char *name)
{
    for (int i = 0; all_types[i] != NULL; i++)
        if (strcmp(all_types[i]->name, name) == 0)
            return all_types[i];
    return NULL;
}

anet_stepper *anet_stepper_alloc(const anet_stepper_type *t, const anet_lattice *lat, double cutoff,
                                 const anet_stepper_desc *desc)
{
    static const anet_stepper_desc defaults = {.tolerance = 0.0};
    anet_stepper *st = calloc(1, sizeof *st);
    if (st == NULL)
        return NULL;
    st->type = t;
    st->n = lat->n_nodes;
    st->lat = lat;
    st->cutoff = cutoff;
    st->forces = anet_forces_alloc(lat, cutoff);
    st->s = calloc((size_t)t->n_scratch, sizeof *st->s);
    if (st->forces == NULL || st->s == NULL)
        goto fail;
    if (desc != NULL && desc->threads > 1 &&
        anet_forces_set_threads(st->forces, desc->threads) != 0)
        goto fail;
    for (int i = 0; i < t->n_scratch; i++) {
        st->s[i] = calloc((size_t)st->n, sizeof(double));
        if (st->s[i] == NULL)
            goto fail;
    }
    if (t->alloc != NULL && (st->state = t->alloc(lat, desc != NULL ? desc : &defaults)) == NULL)
        goto fail;
    return st;
fail:
    anet_stepper_free(st);
    return NULL;
}

void anet_stepper_free(anet_stepper *st)
{
    if (st == NULL)
        return;
    if (st->state != NULL && st->type->free != NULL)
        st->type->free(st->state);
    if (st->s != NULL)
        for (int i = 0; i < st->type->n_scratch; i++)
            free(st->s[i]);
    free(st->s);
    anet_forces_free(st->forces);
    free(st);
}

int anet_stepper_apply(anet_stepper *st, const double *fa, double dt, double *x, double *y)
{
    return st->type->step(st, st->state, fa, dt, x, y);
}

void anet_stepper_set_eval_budget(anet_stepper *st, long max_evals)
{
    st->eval_budget = max_evals > 0 ? max_evals : 0;
}

void anet_stepper_eval(anet_stepper *st, const double *fa, const double *x, const double *y,
                       double *fx, double *fy)
{
    anet_forces_apply(st->forces, x, y, fa, fx, fy);
    st->force_evals++;
}

const anet_stepper_type *anet_stepper_type_of(const anet_stepper *st)
{
    return st->type;
}

long anet_stepper_force_evals(const anet_stepper *st)
{
    return st->force_evals;
}

void anet_stepper_get_counters(const anet_stepper *st, anet_stepper_counters *c)
{
    *c = (anet_stepper_counters){0};
    if (st->type->counters != NULL && st->state != NULL)
        st->type->counters(st->state, c);
}

anet_forces *anet_stepper_forces(anet_stepper *st)
{
    return st->forces;
}

void anet_stepper_save(const anet_stepper *st, anet_blob *b)
{
    size_t n = strlen(st->type->name);
    anet_blob_u32(b, (uint32_t)n);
    anet_blob_bytes(b, st->type->name, n);
    anet_blob_i64(b, st->force_evals);
    if (st->type->save != NULL)
        st->type->save(st, st->state, b);
}

int anet_stepper_restore(anet_stepper *st, anet_blob_in *r, char *why, size_t why_n)
{
    char name[64] = "";
    uint32_t n = anet_blob_get_u32(r);
    if (n < sizeof name)
        anet_blob_get(r, name, n);
    if (r->failed || n >= sizeof name || strcmp(name, st->type->name) != 0) {
        snprintf(why, why_n, "the method '%.*s', the scene's is '%s'", n < sizeof name ? (int)n : 0,
                 name, st->type->name);
        return ANET_EINPUT;
    }
    int64_t evals = anet_blob_get_i64(r);
    st->force_evals = evals >= 0 ? (long)evals : 0;
    int bad = evals < 0;
    if (st->type->restore != NULL)
        bad |= st->type->restore(st, st->state, r);
    if (r->failed || bad) {
        snprintf(why, why_n, "%s of method '%s'",
                 r->failed ? "missing state" : "a state out of range", st->type->name);
        return ANET_EINPUT;
    }
    return ANET_OK;
}
