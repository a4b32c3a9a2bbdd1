/*
 * model.c - planar snake robot model (1): parameters, kinematic helpers,
 * friction, and the O(N) right-hand side. See model.h for the equations and
 * the conventions.
 *
 * Index conventions inside this file (0-based): links k = 0..n-1, joints
 * j = 0..n-2; joint j joins links j and j+1. With that,
 *   (A y)_j   = y_j + y_{j+1}          (D y)_j   = y_j - y_{j+1}
 *   (A^T z)_k = z_{k-1} + z_k          (D^T z)_k = z_k - z_{k-1}
 * where z_{-1} = z_{n-1} = 0.
 */
#include "model.h"
#include "model_internal.h"

#include <math.h>
#include <stddef.h>

#define MAXN SNAKE_SIM_MAX_LINKS
#define MAXJ (SNAKE_SIM_MAX_LINKS - 1)

/* ------------------------------------------------------------------ */
/* Parameters                                                          */

int snake_model_params_default(snake_model_params_t *p, int n)
{
    if (p == NULL) {
        return SNAKE_SIM_E_NULL;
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
        return SNAKE_SIM_E_RANGE;
    }
    return SNAKE_SIM_OK;
}

static int pos_finite(double v) { return isfinite(v) && v > 0.0; }
static int nonneg_finite(double v) { return isfinite(v) && v >= 0.0; }

int snake_model_params_check(const snake_model_params_t *p)
{
    if (p == NULL) {
        return SNAKE_SIM_E_NULL;
    }
    if (p->n < 2 || p->n > SNAKE_SIM_MAX_LINKS) {
        return SNAKE_SIM_E_RANGE;
    }
    if (p->friction != SNAKE_FRICTION_COULOMB && p->friction != SNAKE_FRICTION_VISCOUS) {
        return SNAKE_SIM_E_RANGE;
    }
    if (p->solver != SNAKE_SOLVER_FAST && p->solver != SNAKE_SOLVER_DENSE) {
        return SNAKE_SIM_E_RANGE;
    }
    if (!pos_finite(p->l) || !pos_finite(p->m) || !pos_finite(p->J)) {
        return SNAKE_SIM_E_PARAM;
    }
    if (!nonneg_finite(p->g) || !nonneg_finite(p->mu_t) || !nonneg_finite(p->mu_n) ||
        !nonneg_finite(p->c_t) || !nonneg_finite(p->c_n) || !nonneg_finite(p->coulomb_eps)) {
        return SNAKE_SIM_E_PARAM;
    }
    return SNAKE_SIM_OK;
}

const char *snake_model_strerror(int status)
{
    switch (status) {
    case SNAKE_SIM_OK: return "ok";
    case SNAKE_SIM_E_NULL: return "NULL pointer";
    case SNAKE_SIM_E_RANGE: return "number of links or an enum value out of range";
    case SNAKE_SIM_E_PARAM: return "parameter NaN/inf or out of its domain";
    case SNAKE_SIM_E_NONFINITE: return "state, input or step not finite (or diverged)";
    case SNAKE_SIM_E_NUMERIC: return "factorisation failed (not positive definite)";
    default: return "unknown status";
    }
}

int snake_model__all_finite(const double *v, int n)
{
    int i;
    /* Summing 0*v keeps the loop branch free: NaN/inf make the sum NaN. */
    double acc = 0.0;
    for (i = 0; i < n; i++) {
        acc += 0.0 * v[i];
    }
    return acc == 0.0;
}

/* ------------------------------------------------------------------ */
/* Tridiagonal solves with D D^T = tridiag(-1, 2, -1) of size nj.      */
/*                                                                     */
/* Thomas' algorithm on this constant matrix has the pivots            */
/* (j+2)/(j+1), so the elimination factors are w_j = (j+1)/(j+2) and   */
/* no division is needed at solve time.                                */

static void ddt_weights(int nj, double *w)
{
    int j;
    for (j = 0; j < nj; j++) {
        w[j] = (double)(j + 1) / (double)(j + 2);
    }
}

/* Solves (D D^T) z = d in place, for `nr` right-hand sides stored as
 * separate arrays d[0..nr-1], each of length nj. */
static void ddt_solve(int nj, const double *w, int nr, double *const *d)
{
    int j, r;
    for (r = 0; r < nr; r++) {
        double *v = d[r];
        double prev = 0.0;
        for (j = 0; j < nj; j++) {
            prev = w[j] * (v[j] + prev);
            v[j] = prev;
        }
        for (j = nj - 2; j >= 0; j--) {
            v[j] += w[j] * v[j + 1];
        }
    }
}

/* ------------------------------------------------------------------ */
/* Kinematics                                                          */

static int check_px(const snake_model_params_t *p, const double *x)
{
    int st = snake_model_params_check(p);
    if (st != SNAKE_SIM_OK) {
        return st;
    }
    if (x == NULL) {
        return SNAKE_SIM_E_NULL;
    }
    return SNAKE_SIM_OK;
}

/* out = K^T v = D^T (D D^T)^-1 A v (length n), for two vectors at once. */
static void kt_apply2(int n, const double *w, const double *v1, const double *v2,
                      double *o1, double *o2)
{
    double z1[MAXJ], z2[MAXJ];
    double *zz[2];
    int j, k;
    const int nj = n - 1;
    if (n < 2 || n > MAXN) {
        return;
    }
    for (j = 0; j < nj; j++) {
        z1[j] = v1[j] + v1[j + 1];
        z2[j] = v2[j] + v2[j + 1];
    }
    zz[0] = z1;
    zz[1] = z2;
    ddt_solve(nj, w, 2, zz);
    o1[0] = z1[0];
    o2[0] = z2[0];
    for (k = 1; k < nj; k++) {
        o1[k] = z1[k] - z1[k - 1];
        o2[k] = z2[k] - z2[k - 1];
    }
    o1[nj] = -z1[nj - 1];
    o2[nj] = -z2[nj - 1];
}

int snake_model_positions(const snake_model_params_t *p, const double *x, double *X, double *Y)
{
    double s[MAXN], c[MAXN], kc[MAXN], ks[MAXN], w[MAXJ];
    int k, n, st = check_px(p, x);
    if (st != SNAKE_SIM_OK) {
        return st;
    }
    n = p->n;
    if (n < 2 || n > MAXN) { /* (checked already; tells the compiler the loops run) */
        return SNAKE_SIM_E_RANGE;
    }
    for (k = 0; k < n; k++) {
        s[k] = sin(x[k]);
        c[k] = cos(x[k]);
    }
    ddt_weights(n - 1, w);
    kt_apply2(n, w, c, s, kc, ks);
    for (k = 0; k < n; k++) {
        if (X != NULL) {
            X[k] = -p->l * kc[k] + x[n];
        }
        if (Y != NULL) {
            Y[k] = -p->l * ks[k] + x[n + 1];
        }
    }
    return SNAKE_SIM_OK;
}

/* dX = l K^T S dtheta + dpx, dY = -l K^T C dtheta + dpy. */
static void link_velocities(const snake_model_params_t *p, const double *x,
                            const double *s, const double *c, const double *w,
                            double *dX, double *dY)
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
    kt_apply2(n, w, a1, a2, o1, o2);
    for (k = 0; k < n; k++) {
        dX[k] = p->l * o1[k] + dpx;
        dY[k] = -p->l * o2[k] + dpy;
    }
}

int snake_model_velocities(const snake_model_params_t *p, const double *x, double *dX, double *dY)
{
    double s[MAXN], c[MAXN], w[MAXJ], vx[MAXN], vy[MAXN];
    int k, n, st = check_px(p, x);
    if (st != SNAKE_SIM_OK) {
        return st;
    }
    n = p->n;
    if (n < 2 || n > MAXN) { /* (checked already; tells the compiler the loops run) */
        return SNAKE_SIM_E_RANGE;
    }
    for (k = 0; k < n; k++) {
        s[k] = sin(x[k]);
        c[k] = cos(x[k]);
    }
    ddt_weights(n - 1, w);
    link_velocities(p, x, s, c, w, vx, vy);
    for (k = 0; k < n; k++) {
        if (dX != NULL) {
            dX[k] = vx[k];
        }
        if (dY != NULL) {
            dY[k] = vy[k];
        }
    }
    return SNAKE_SIM_OK;
}

int snake_model_joint_angles(const snake_model_params_t *p, const double *x, double *phi, double *dphi)
{
    int j, n, st = check_px(p, x);
    if (st != SNAKE_SIM_OK) {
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
    return SNAKE_SIM_OK;
}

double snake_model_heading(const snake_model_params_t *p, const double *x)
{
    double acc = 0.0;
    int k;
    if (check_px(p, x) != SNAKE_SIM_OK) {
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
    if (snake_model_velocities(p, x, dX, dY) != SNAKE_SIM_OK) {
        return NAN;
    }
    n = p->n;
    for (k = 0; k < n; k++) {
        lin += dX[k] * dX[k] + dY[k] * dY[k];
        rot += x[n + 2 + k] * x[n + 2 + k];
    }
    return 0.5 * p->m * lin + 0.5 * p->J * rot;
}

int snake_model_momentum(const snake_model_params_t *p, const double *x, double P[2])
{
    int n, st = check_px(p, x);
    if (st != SNAKE_SIM_OK) {
        return st;
    }
    if (P == NULL) {
        return SNAKE_SIM_E_NULL;
    }
    n = p->n;
    P[0] = (double)n * p->m * x[2 * n + 2];
    P[1] = (double)n * p->m * x[2 * n + 3];
    return SNAKE_SIM_OK;
}

/* ------------------------------------------------------------------ */
/* Friction                                                            */

static double sgn_eps(double v, double eps)
{
    if (eps > 0.0) {
        return v / sqrt(v * v + eps * eps);
    }
    return (v > 0.0) ? 1.0 : ((v < 0.0) ? -1.0 : 0.0);
}

void snake_model__friction_law(const snake_model_params_t *p, const double *s,
                               const double *c, const double *dX,
                               const double *dY, double *fx, double *fy)
{
    const int n = p->n;
    int k;
    if (p->friction == SNAKE_FRICTION_VISCOUS) {
        for (k = 0; k < n; k++) {
            const double vt = c[k] * dX[k] + s[k] * dY[k];
            const double vn = -s[k] * dX[k] + c[k] * dY[k];
            const double ft = -p->c_t * vt, fn = -p->c_n * vn;
            fx[k] = c[k] * ft - s[k] * fn;
            fy[k] = s[k] * ft + c[k] * fn;
        }
    } else {
        const double mg = p->m * p->g, eps = p->coulomb_eps;
        for (k = 0; k < n; k++) {
            const double vt = c[k] * dX[k] + s[k] * dY[k];
            const double vn = -s[k] * dX[k] + c[k] * dY[k];
            const double ft = -mg * p->mu_t * sgn_eps(vt, eps);
            const double fn = -mg * p->mu_n * sgn_eps(vn, eps);
            fx[k] = c[k] * ft - s[k] * fn;
            fy[k] = s[k] * ft + c[k] * fn;
        }
    }
}

int snake_model_friction(const snake_model_params_t *p, const double *x, double *fx, double *fy)
{
    double s[MAXN], c[MAXN], w[MAXJ], vx[MAXN], vy[MAXN];
    int k, n, st = check_px(p, x);
    if (st != SNAKE_SIM_OK) {
        return st;
    }
    if (fx == NULL || fy == NULL) {
        return SNAKE_SIM_E_NULL;
    }
    n = p->n;
    if (n < 2 || n > MAXN) { /* (checked already; tells the compiler the loops run) */
        return SNAKE_SIM_E_RANGE;
    }
    for (k = 0; k < n; k++) {
        s[k] = sin(x[k]);
        c[k] = cos(x[k]);
    }
    ddt_weights(n - 1, w);
    link_velocities(p, x, s, c, w, vx, vy);
    snake_model__friction_law(p, s, c, vx, vy, fx, fy);
    return SNAKE_SIM_OK;
}

/* ------------------------------------------------------------------ */
/* Right-hand side, O(N)                                               */

/*
 * theta'' = M^-1 r with M = J I + m l^2 G^T T^-1 G. Woodbury:
 *   M^-1 r = (r - G^T B^-1 G r) / J,  B = (J / (m l^2)) T + G G^T,
 * B is 2(N-1) square; ordering its unknowns per joint as (x_j, y_j) makes it
 * block tridiagonal with symmetric 2x2 blocks:
 *   diag  D_j = [2a + s_j^2 + s_{j+1}^2,      s_j c_j + s_{j+1} c_{j+1}]
 *               [s_j c_j + s_{j+1} c_{j+1},   2a + c_j^2 + c_{j+1}^2   ]
 *   off   E_j = [-a + s_{j+1}^2,    s_{j+1} c_{j+1}]   (between j and j+1)
 *               [s_{j+1} c_{j+1},   -a + c_{j+1}^2 ]
 * with a = J / (m l^2). B is symmetric positive definite (T is, G G^T is
 * semidefinite), so block elimination without pivoting is safe.
 */
static int rhs_fast(const snake_model_params_t *p, const double *x, const double *u, double *dx)
{
    const int n = p->n, nj = n - 1;
    const double l = p->l, m = p->m, J = p->J, ml2 = m * l * l;
    const double a = J / ml2;
    const double *dth = x + n + 2;
    double s[MAXN], c[MAXN], w[MAXJ], vx[MAXN], vy[MAXN], fx[MAXN], fy[MAXN];
    double q1[MAXJ], q2[MAXJ], q3[MAXJ], q4[MAXJ];
    double *qq[4];
    double r[MAXN];
    /* block elimination storage: inverse pivots (sym 2x2), P = Dhinv E, rhs */
    double i11[MAXJ], i12[MAXJ], i22[MAXJ];
    double yx[MAXJ], yy[MAXJ];
    double sumfx = 0.0, sumfy = 0.0;
    int j, k;

    if (n < 2 || n > MAXN) { /* (checked already; tells the compiler the loops run) */
        return SNAKE_SIM_E_RANGE;
    }
    for (k = 0; k < n; k++) {
        s[k] = sin(x[k]);
        c[k] = cos(x[k]);
    }
    ddt_weights(nj, w);
    link_velocities(p, x, s, c, w, vx, vy);
    snake_model__friction_law(p, s, c, vx, vy, fx, fy);

    /* q1 = Q A (C dth^2), q2 = Q A (S dth^2), q3 = Q D fx, q4 = Q D fy,
     * Q = (D D^T)^-1. */
    for (j = 0; j < nj; j++) {
        const double w0 = dth[j] * dth[j], w1 = dth[j + 1] * dth[j + 1];
        q1[j] = c[j] * w0 + c[j + 1] * w1;
        q2[j] = s[j] * w0 + s[j + 1] * w1;
        q3[j] = fx[j] - fx[j + 1];
        q4[j] = fy[j] - fy[j + 1];
    }
    qq[0] = q1;
    qq[1] = q2;
    qq[2] = q3;
    qq[3] = q4;
    ddt_solve(nj, w, 4, qq);

    /* r = D^T u - W dth^2 + l S K fx - l C K fy, with A^T applied to q. */
    for (k = 0; k < n; k++) {
        const double z1 = (k > 0 ? q1[k - 1] : 0.0) + (k < nj ? q1[k] : 0.0);
        const double z2 = (k > 0 ? q2[k - 1] : 0.0) + (k < nj ? q2[k] : 0.0);
        const double z3 = (k > 0 ? q3[k - 1] : 0.0) + (k < nj ? q3[k] : 0.0);
        const double z4 = (k > 0 ? q4[k - 1] : 0.0) + (k < nj ? q4[k] : 0.0);
        const double dtu = (k < nj ? u[k] : 0.0) - (k > 0 ? u[k - 1] : 0.0);
        r[k] = dtu - ml2 * (s[k] * z1 - c[k] * z2) + l * (s[k] * z3 - c[k] * z4);
        sumfx += fx[k];
        sumfy += fy[k];
    }

    /* Block forward elimination on B z = G r; b_j = [(A S r)_j, (A C r)_j]. */
    {
        double p11 = 0.0, p12 = 0.0, p21 = 0.0, p22 = 0.0; /* P_{j-1} = Dhinv_{j-1} E_{j-1} */
        double e11 = 0.0, e12 = 0.0, e22 = 0.0;             /* E_{j-1} */
        for (j = 0; j < nj; j++) {
            const double sj = s[j], cj = c[j], s1 = s[j + 1], c1 = c[j + 1];
            double d11 = 2.0 * a + sj * sj + s1 * s1;
            double d12 = sj * cj + s1 * c1;
            double d22 = 2.0 * a + cj * cj + c1 * c1;
            double bx = sj * r[j] + s1 * r[j + 1];
            double by = cj * r[j] + c1 * r[j + 1];
            double det;
            if (j > 0) {
                /* Dh_j = D_j - E P ; y_j = b_j - P^T y_{j-1} */
                d11 -= e11 * p11 + e12 * p21;
                d12 -= e11 * p12 + e12 * p22;
                d22 -= e12 * p12 + e22 * p22;
                bx -= p11 * yx[j - 1] + p21 * yy[j - 1];
                by -= p12 * yx[j - 1] + p22 * yy[j - 1];
            }
            det = d11 * d22 - d12 * d12;
            if (!(det > 0.0) || !(d11 > 0.0)) {
                return SNAKE_SIM_E_NUMERIC;
            }
            i11[j] = d22 / det;
            i12[j] = -d12 / det;
            i22[j] = d11 / det;
            yx[j] = bx;
            yy[j] = by;
            if (j + 1 < nj) {
                const double sn = s[j + 1], cn = c[j + 1];
                e11 = -a + sn * sn;
                e12 = sn * cn;
                e22 = -a + cn * cn;
                p11 = i11[j] * e11 + i12[j] * e12;
                p12 = i11[j] * e12 + i12[j] * e22;
                p21 = i12[j] * e11 + i22[j] * e12;
                p22 = i12[j] * e12 + i22[j] * e22;
            }
        }
    }
    /* Back substitution: z_j = Dhinv_j (y_j - E_j z_{j+1}); z into yx/yy. */
    {
        double zx = 0.0, zy = 0.0;
        for (j = nj - 1; j >= 0; j--) {
            double bx = yx[j], by = yy[j];
            if (j + 1 < nj) {
                const double sn = s[j + 1], cn = c[j + 1];
                bx -= (-a + sn * sn) * zx + sn * cn * zy;
                by -= sn * cn * zx + (-a + cn * cn) * zy;
            }
            zx = i11[j] * bx + i12[j] * by;
            zy = i12[j] * bx + i22[j] * by;
            yx[j] = zx;
            yy[j] = zy;
        }
    }
    /* theta'' = (r - S A^T zx - C A^T zy) / J */
    for (k = 0; k < n; k++) {
        const double azx = (k > 0 ? yx[k - 1] : 0.0) + (k < nj ? yx[k] : 0.0);
        const double azy = (k > 0 ? yy[k - 1] : 0.0) + (k < nj ? yy[k] : 0.0);
        dx[n + 2 + k] = (r[k] - s[k] * azx - c[k] * azy) / J;
    }
    for (k = 0; k < n; k++) {
        dx[k] = dth[k];
    }
    dx[n] = x[2 * n + 2];
    dx[n + 1] = x[2 * n + 3];
    dx[2 * n + 2] = sumfx / ((double)n * m);
    dx[2 * n + 3] = sumfy / ((double)n * m);
    return SNAKE_SIM_OK;
}

int snake_model_rhs(const snake_model_params_t *p, double t, const double *x,
                    const double *u, double *dx)
{
    int st = snake_model_params_check(p);
    (void)t;
    if (st != SNAKE_SIM_OK) {
        return st;
    }
    if (x == NULL || u == NULL || dx == NULL) {
        return SNAKE_SIM_E_NULL;
    }
    if (!snake_model__all_finite(x, SNAKE_SIM_STATE_LEN(p->n)) ||
        !snake_model__all_finite(u, p->n - 1)) {
        return SNAKE_SIM_E_NONFINITE;
    }
    if (p->solver == SNAKE_SOLVER_DENSE) {
        return snake_model__rhs_dense(p, x, u, dx);
    }
    return rhs_fast(p, x, u, dx);
}
