/* SPDX-License-Identifier: MIT
 * model.c - planar snake robot model (1): parameters, kinematic helpers,
 * the friction forces, and the checked right-hand side, which dispatches to
 * the O(N) solver (model_fast.c) or the dense one (model_dense.c). See model.h
 * for the equations and the conventions, model_internal.h for the layering.
 *
 * Index conventions inside this file (0-based): links k = 0..n-1, joints
 * j = 0..n-2; joint j joins links j and j+1. With that,
 *   (A y)_j   = y_j + y_{j+1}          (D y)_j   = y_j - y_{j+1}
 *   (A^T z)_k = z_{k-1} + z_k          (D^T z)_k = z_k - z_{k-1}
 * where z_{-1} = z_{n-1} = 0.
 */
#include "model_internal.h"

#include <math.h>
#include <stddef.h>

#define MAXN SNAKE_MODEL__MAXN
#define MAXJ SNAKE_MODEL__MAXJ

/* ------------------------------------------------------------------ */
/* Parameters                                                          */

snake_status_t snake_model_params_default(snake_model_params_t *p, int n)
{
    if (p == NULL) {
        return SNAKE_E_NULL;
    }
    p->n = n;
    p->l = 0.1;
    p->m = 1.0;
    p->J = p->m * p->l * p->l / 3.0;
    p->g = 9.81;
    p->friction = SNAKE_FRICTION_COULOMB;
    p->mu_t = 0.1;
    p->mu_n = 1.0;
    p->c_t = 0.5;
    p->c_n = 3.0;
    p->coulomb_eps = SNAKE_SIM_DEFAULT_COULOMB_EPS;
    p->solver = SNAKE_SOLVER_FAST;
    if (n < 2 || n > SNAKE_SIM_MAX_LINKS) {
        return SNAKE_E_RANGE;
    }
    return SNAKE_OK;
}

static int pos_finite(double v)
{
    return isfinite(v) && v > 0.0;
}
static int nonneg_finite(double v)
{
    return isfinite(v) && v >= 0.0;
}

snake_status_t snake_model_params_check(const snake_model_params_t *p)
{
    if (p == NULL) {
        return SNAKE_E_NULL;
    }
    if (p->n < 2 || p->n > SNAKE_SIM_MAX_LINKS) {
        return SNAKE_E_RANGE;
    }
    if (p->friction != SNAKE_FRICTION_COULOMB && p->friction != SNAKE_FRICTION_VISCOUS) {
        return SNAKE_E_RANGE;
    }
    if (p->solver != SNAKE_SOLVER_FAST && p->solver != SNAKE_SOLVER_DENSE) {
        return SNAKE_E_RANGE;
    }
    if (!isfinite(p->l) || !isfinite(p->m) || !isfinite(p->J) || !isfinite(p->g) ||
        !isfinite(p->mu_t) || !isfinite(p->mu_n) || !isfinite(p->c_t) || !isfinite(p->c_n) ||
        !isfinite(p->coulomb_eps)) {
        return SNAKE_E_NONFINITE;
    }
    if (!pos_finite(p->l) || !pos_finite(p->m) || !pos_finite(p->J)) {
        return SNAKE_E_RANGE;
    }
    if (!nonneg_finite(p->g) || !nonneg_finite(p->mu_t) || !nonneg_finite(p->mu_n) ||
        !nonneg_finite(p->c_t) || !nonneg_finite(p->c_n) || !nonneg_finite(p->coulomb_eps)) {
        return SNAKE_E_RANGE;
    }
    return SNAKE_OK;
}

const char *snake_model_strerror(snake_status_t status)
{
    switch (status) {
    case SNAKE_OK: return "ok";
    case SNAKE_E_NULL: return "NULL pointer";
    case SNAKE_E_RANGE: return "number of links, an enum value or a parameter out of range";
    case SNAKE_E_NONFINITE: return "parameter, state, input or step not finite (or diverged)";
    case SNAKE_E_SINGULAR: return "factorisation failed (not positive definite)";
    default: return "unknown status";
    }
}

/* ------------------------------------------------------------------ */
/* The (D D^T)^-1 products, as prefix sums.                            */
/*                                                                     */
/* D is onto R^(N-1) with null space span(e), so                       */
/*   D^T (D D^T)^-1 = D^+ : a -> the zero-mean y with D y = a,          */
/*   (D D^T)^-1 D f  = z  : D^T z = f - mean(f) e, z_j = sum_{i<=j} (f_i - mean f). */
/* Both are one running sum each (no division, a short dependency       */
/* chain), and (D D^T)^-1 a for a general a is the second applied to    */
/* any y with D y = a. The dense path in model_dense.c builds the same  */
/* matrices explicitly, which is what the fast/dense test compares.     */

/* o1 = D^+ a1, o2 = D^+ a2 (a of length n-1, o of length n). */
static void dplus2(int n, const double *a1, const double *a2, double *o1, double *o2)
{
    double y1 = 0.0, y2 = 0.0, m1 = 0.0, m2 = 0.0;
    int k;
    o1[0] = 0.0;
    o2[0] = 0.0;
    for (k = 1; k < n; k++) {
        y1 -= a1[k - 1];
        y2 -= a2[k - 1];
        o1[k] = y1;
        o2[k] = y2;
        m1 += y1;
        m2 += y2;
    }
    m1 /= (double)n;
    m2 /= (double)n;
    for (k = 0; k < n; k++) {
        o1[k] -= m1;
        o2[k] -= m2;
    }
}

/* K^T v = D^+ A v, for two vectors v1, v2 of length n. */
static void kt_apply2(int n, const double *v1, const double *v2, double *o1, double *o2)
{
    double a1[MAXJ], a2[MAXJ];
    int j;
    if (n < 2 || n > MAXN) {
        return;
    }
    for (j = 0; j < n - 1; j++) {
        a1[j] = v1[j] + v1[j + 1];
        a2[j] = v2[j] + v2[j + 1];
    }
    dplus2(n, a1, a2, o1, o2);
}

/* ------------------------------------------------------------------ */
/* Kinematics                                                          */

static snake_status_t check_px(const snake_model_params_t *p, const double *x)
{
    snake_status_t st = snake_model_params_check(p);
    if (st != SNAKE_OK) {
        return st;
    }
    if (x == NULL) {
        return SNAKE_E_NULL;
    }
    return SNAKE_OK;
}

/* check_px, and *n = p->n in 2 .. MAXN (checked already by the params
 * check; restated so the compiler knows the loops run). */
static snake_status_t check_px_n(const snake_model_params_t *p, const double *x, int *n)
{
    snake_status_t st = check_px(p, x);
    if (st != SNAKE_OK) {
        return st;
    }
    *n = p->n;
    return (*n < 2 || *n > MAXN) ? SNAKE_E_RANGE : SNAKE_OK;
}

/* X = -l K^T C + px, Y = -l K^T S + py (the link centres). */
static void link_positions(const snake_model_params_t *p, const double *x, const double *s,
                           const double *c, double *X, double *Y)
{
    double kc[MAXN], ks[MAXN];
    const int n = p->n;
    int k;
    if (n < 2 || n > MAXN) {
        return;
    }
    kt_apply2(n, c, s, kc, ks);
    for (k = 0; k < n; k++) {
        X[k] = -p->l * kc[k] + x[n];
        Y[k] = -p->l * ks[k] + x[n + 1];
    }
}

/* Copies the n values of a into out, unless out is NULL. */
static void copy_out(int n, const double *a, double *out)
{
    int k;
    if (out == NULL) {
        return;
    }
    for (k = 0; k < n; k++) {
        out[k] = a[k];
    }
}

snake_status_t snake_model_positions(const snake_model_params_t *p, const double *x, double *X,
                                     double *Y)
{
    double s[MAXN], c[MAXN], px[MAXN], py[MAXN];
    int n = 0;
    snake_status_t st = check_px_n(p, x, &n);
    if (st != SNAKE_OK) {
        return st;
    }
    snake_model__sincos(n, x, s, c);
    link_positions(p, x, s, c, px, py);
    copy_out(n, px, X);
    copy_out(n, py, Y);
    return SNAKE_OK;
}

/* dX = l K^T S dtheta + dpx, dY = -l K^T C dtheta + dpy. */
static void link_velocities(const snake_model_params_t *p, const double *x, const double *s,
                            const double *c, double *dX, double *dY)
{
    double a1[MAXN], a2[MAXN], o1[MAXN], o2[MAXN];
    const int n = p->n;
    const double *dth = x + n + 2;
    const double dpx = x[2 * n + 2], dpy = x[2 * n + 3];
    int k;
    if (n < 2 || n > MAXN) {
        return;
    }
    for (k = 0; k < n; k++) {
        a1[k] = s[k] * dth[k];
        a2[k] = c[k] * dth[k];
    }
    kt_apply2(n, a1, a2, o1, o2);
    for (k = 0; k < n; k++) {
        dX[k] = p->l * o1[k] + dpx;
        dY[k] = -p->l * o2[k] + dpy;
    }
}

void snake_model__link_state(const snake_model_params_t *p, const double *x, const double *s,
                             const double *c, double *X, double *Y, double *dX, double *dY)
{
    link_positions(p, x, s, c, X, Y);
    link_velocities(p, x, s, c, dX, dY);
}

snake_status_t snake_model_velocities(const snake_model_params_t *p, const double *x, double *dX,
                                      double *dY)
{
    double s[MAXN], c[MAXN], vx[MAXN], vy[MAXN];
    int n = 0;
    snake_status_t st = check_px_n(p, x, &n);
    if (st != SNAKE_OK) {
        return st;
    }
    snake_model__sincos(n, x, s, c);
    link_velocities(p, x, s, c, vx, vy);
    copy_out(n, vx, dX);
    copy_out(n, vy, dY);
    return SNAKE_OK;
}

snake_status_t snake_model_joint_angles(const snake_model_params_t *p, const double *x, double *phi,
                                        double *dphi)
{
    int j, n;
    snake_status_t st = check_px(p, x);
    if (st != SNAKE_OK) {
        return st;
    }
    n = p->n;
    for (j = 0; j < n - 1; j++) {
        if (phi != NULL) {
            phi[j] = x[j] - x[j + 1];
        }
        if (dphi != NULL) {
            dphi[j] = x[n + 2 + j] - x[n + 3 + j];
        }
    }
    return SNAKE_OK;
}

double snake_model_heading(const snake_model_params_t *p, const double *x)
{
    double acc = 0.0;
    int k;
    if (check_px(p, x) != SNAKE_OK) {
        return NAN;
    }
    for (k = 0; k < p->n; k++) {
        acc += x[k];
    }
    return acc / (double)p->n;
}

double snake_model_kinetic_energy(const snake_model_params_t *p, const double *x)
{
    double dX[MAXN], dY[MAXN], lin = 0.0, rot = 0.0;
    int k, n;
    if (snake_model_velocities(p, x, dX, dY) != SNAKE_OK) {
        return NAN;
    }
    n = p->n;
    for (k = 0; k < n; k++) {
        lin += dX[k] * dX[k] + dY[k] * dY[k];
        rot += x[n + 2 + k] * x[n + 2 + k];
    }
    return 0.5 * p->m * lin + 0.5 * p->J * rot;
}

snake_status_t snake_model_momentum(const snake_model_params_t *p, const double *x, double P[2])
{
    int n;
    snake_status_t st = check_px(p, x);
    if (st != SNAKE_OK) {
        return st;
    }
    if (P == NULL) {
        return SNAKE_E_NULL;
    }
    n = p->n;
    P[0] = (double)n * p->m * x[2 * n + 2];
    P[1] = (double)n * p->m * x[2 * n + 3];
    return SNAKE_OK;
}

/* ------------------------------------------------------------------ */
/* Friction (the law itself is in model_internal.h)                    */

snake_status_t snake_model_friction(const snake_model_params_t *p, const double *x, double *fx,
                                    double *fy)
{
    double s[MAXN], c[MAXN], vx[MAXN], vy[MAXN];
    int n;
    snake_status_t st = check_px(p, x);
    if (st != SNAKE_OK) {
        return st;
    }
    if (fx == NULL || fy == NULL) {
        return SNAKE_E_NULL;
    }
    n = p->n;
    if (n < 2 || n > MAXN) { /* (checked already; tells the compiler the loops run) */
        return SNAKE_E_RANGE;
    }
    snake_model__sincos(n, x, s, c);
    link_velocities(p, x, s, c, vx, vy);
    snake_model__friction_law(p, s, c, vx, vy, fx, fy);
    return SNAKE_OK;
}

/* ------------------------------------------------------------------ */
/* Right-hand side: checks, then the solver params.solver names         */

snake_status_t snake_model_rhs(const snake_model_params_t *p, double t, const double *x,
                               const double *u, double *dx)
{
    snake_status_t st = snake_model_params_check(p);
    (void)t;
    if (st != SNAKE_OK) {
        return st;
    }
    if (x == NULL || u == NULL || dx == NULL) {
        return SNAKE_E_NULL;
    }
    if (!snake_model__all_finite(x, SNAKE_SIM_STATE_LEN(p->n)) ||
        !snake_model__all_finite(u, p->n - 1)) {
        return SNAKE_E_NONFINITE;
    }
    return snake_model__rhs_unchecked(p, x, u, dx);
}

snake_status_t snake_model__rhs_unchecked(const snake_model_params_t *p, const double *x,
                                          const double *u, double *dx)
{
    if (p->solver == SNAKE_SOLVER_DENSE) {
        return snake_model__rhs_dense(p, x, u, NULL, dx);
    }
    return snake_model__rhs_fast(p, x, u, NULL, dx);
}
