/* SPDX-License-Identifier: MIT
 * model_fast.c - the O(N) right-hand side of model (1) (model.h, "Two
 * solvers"): running sums for the (D D^T)^-1 products and a block-tridiagonal
 * Woodbury solve for theta''. Parameters and inputs are checked by the caller.
 *
 * Index conventions (0-based): links k = 0..n-1, joints j = 0..n-2; joint j
 * joins links j and j+1. With that,
 *   (A y)_j   = y_j + y_{j+1}          (D y)_j   = y_j - y_{j+1}
 *   (A^T z)_k = z_{k-1} + z_k          (D^T z)_k = z_k - z_{k-1}
 * where z_{-1} = z_{n-1} = 0.
 */
#include "model_internal.h"

#include <math.h>
#include <stddef.h>

#define MAXN SNAKE_MODEL__MAXN
#define MAXJ SNAKE_MODEL__MAXJ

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
 *
 * The work is four passes over the links (each a static function below,
 * called once, so the compiler inlines them): running sums; velocities,
 * friction and the factorisation of B; r and the forward substitution; the
 * back substitution, which writes theta''.
 */
typedef struct {
    int n, nj;
    double l, ml2, a, Jinv;
    double s[MAXN], c[MAXN], fx[MAXN], fy[MAXN], r[MAXN];
    double ex[MAXN], ey[MAXN]; /* velocity prefix sums */
    double q1[MAXJ], q2[MAXJ];
    /* factorisation of B: Dh_j^-1 (symmetric) and P_j = Dh_j^-1 E_j */
    double i11[MAXJ], i12[MAXJ], i22[MAXJ];
    double p11[MAXJ], p12[MAXJ], p21[MAXJ], p22[MAXJ];
    double wx[MAXJ], wy[MAXJ]; /* Dh_j^-1 y_j */
    double sumfx, sumfy, mx, my, m1, m2;
} fast_ws_t;

/* Running sums (independent chains, one loop):
 *   ex, ey: D^+ of A (S dth) and A (C dth) before removing the mean
 *           (link velocities dX = l D^+ A S dth + dpx, dY = -l D^+ A C dth + dpy);
 *   q1, q2: solutions g of D g = A (C dth^2), D g = A (S dth^2). */
static void pass_sums(fast_ws_t *w, const double *dth)
{
    const int n = w->n, nj = w->nj;
    const double *s = w->s, *c = w->c;
    double y1 = 0.0, y2 = 0.0, g1 = 0.0, g2 = 0.0;
    double mx = 0.0, my = 0.0, m1 = 0.0, m2 = 0.0;
    double wprev = dth[0] * dth[0];
    int k;
    w->ex[0] = 0.0;
    w->ey[0] = 0.0;
    w->q1[0] = 0.0;
    w->q2[0] = 0.0;
    for (k = 1; k < n; k++) {
        const double wk = dth[k] * dth[k];
        y1 -= s[k - 1] * dth[k - 1] + s[k] * dth[k];
        y2 -= c[k - 1] * dth[k - 1] + c[k] * dth[k];
        g1 -= c[k - 1] * wprev + c[k] * wk;
        g2 -= s[k - 1] * wprev + s[k] * wk;
        wprev = wk;
        w->ex[k] = y1;
        w->ey[k] = y2;
        mx += y1;
        my += y2;
        m1 += g1;
        m2 += g2;
        if (k < nj) {
            w->q1[k] = g1;
            w->q2[k] = g2;
        }
    }
    w->mx = mx / (double)n;
    w->my = my / (double)n;
    w->m1 = m1 / (double)n;
    w->m2 = m2 / (double)n;
}

/* Per link: velocity, friction (the shared law); fused with the
 * factorisation of B (a chain through one division per joint, which depends
 * on the angles only), so that the friction work fills the division's
 * latency. S_{j-1} = E_{j-1} adj(Dh_{j-1}) E_{j-1} and 1/det(Dh_{j-1}), so
 * that Dh_j = D_j - S_{j-1} / det_{j-1}: only det, its reciprocal and one
 * multiply-subtract sit on the loop-carried chain. */
static snake_status_t pass_friction_factor(fast_ws_t *w, const snake_model__friction_coef_t *fc,
                                           const snake_model__ext_t *ext, double dpx, double dpy)
{
    const int n = w->n, nj = w->nj;
    const double l = w->l, a = w->a, mx = w->mx, my = w->my;
    const double *s = w->s, *c = w->c;
    double t11 = 0.0, t12 = 0.0, t22 = 0.0, tinv = 0.0;
    double sumfx = 0.0, sumfy = 0.0;
    int k;
    for (k = 0; k < n; k++) {
        const double vx = l * (w->ex[k] - mx) + dpx;
        const double vy = -l * (w->ey[k] - my) + dpy;
        snake_model__friction_link(fc, s[k], c[k], vx, vy, &w->fx[k], &w->fy[k]);
        if (ext != NULL) {
            w->fx[k] += ext->fx[k];
            w->fy[k] += ext->fy[k];
        }
        sumfx += w->fx[k];
        sumfy += w->fy[k];

        if (k < nj) {
            const double sj = s[k], cj = c[k], s1 = s[k + 1], c1 = c[k + 1];
            /* E_j couples joints j, j+1 through link j+1 */
            const double e11 = -a + s1 * s1, e12 = s1 * c1, e22 = -a + c1 * c1;
            const double d11 = 2.0 * a + sj * sj + s1 * s1 - t11 * tinv;
            const double d12 = sj * cj + s1 * c1 - t12 * tinv;
            const double d22 = 2.0 * a + cj * cj + c1 * c1 - t22 * tinv;
            const double det = d11 * d22 - d12 * d12;
            /* M = adj(Dh_j) E_j */
            const double m11 = d22 * e11 - d12 * e12, m12 = d22 * e12 - d12 * e22;
            const double m21 = d11 * e12 - d12 * e11, m22 = d11 * e22 - d12 * e12;
            if (!(det > 0.0) || !(d11 > 0.0)) {
                return SNAKE_E_SINGULAR;
            }
            tinv = 1.0 / det;
            t11 = e11 * m11 + e12 * m21;
            t12 = e11 * m12 + e12 * m22;
            t22 = e12 * m12 + e22 * m22;
            w->i11[k] = d22 * tinv;
            w->i12[k] = -d12 * tinv;
            w->i22[k] = d11 * tinv;
            w->p11[k] = m11 * tinv; /* P_j = Dh_j^-1 E_j */
            w->p12[k] = m12 * tinv;
            w->p21[k] = m21 * tinv;
            w->p22[k] = m22 * tinv;
        }
    }
    w->sumfx = sumfx;
    w->sumfy = sumfy;
    return SNAKE_OK;
}

/* q1 = Q A (C dth^2), q2 = Q A (S dth^2), q3 = Q D fx, q4 = Q D fy
 * (Q = (D D^T)^-1): running sums of g - mean(g), f - mean(f). Then
 * r = D^T u - W dth^2 + l S K fx - l C K fy, one link behind, and the
 * forward substitution y_j = b_j - P_{j-1}^T y_{j-1} on b_j =
 * [(A S r)_j, (A C r)_j] one joint behind that, keeping w_j = Dh_j^-1 y_j. */
static void pass_forward(fast_ws_t *w, const double *u, const double *tau)
{
    const int n = w->n, nj = w->nj;
    const double l = w->l, ml2 = w->ml2, m1 = w->m1, m2 = w->m2;
    const double *s = w->s, *c = w->c;
    const double fxm = w->sumfx / (double)n, fym = w->sumfy / (double)n;
    double *r = w->r;
    double z1 = 0.0, z2 = 0.0, z3 = 0.0, z4 = 0.0;
    double o1 = 0.0, o2 = 0.0, o3 = 0.0, o4 = 0.0; /* q_{k-1} */
    double yx = 0.0, yy = 0.0;
    int k;
    for (k = 0; k < n; k++) {
        double dtu;
        if (k < nj) {
            z1 += w->q1[k] - m1;
            z2 += w->q2[k] - m2;
            z3 += w->fx[k] - fxm;
            z4 += w->fy[k] - fym;
            dtu = u[k] - (k > 0 ? u[k - 1] : 0.0);
        } else {
            z1 = z2 = z3 = z4 = 0.0;
            dtu = -u[k - 1];
        }
        r[k] = dtu - ml2 * (s[k] * (o1 + z1) - c[k] * (o2 + z2)) +
               l * (s[k] * (o3 + z3) - c[k] * (o4 + z4));
        if (tau != NULL) {
            r[k] += tau[k];
        }
        o1 = z1;
        o2 = z2;
        o3 = z3;
        o4 = z4;
        if (k > 0) {
            const int jj = k - 1;
            double bx = s[jj] * r[jj] + s[k] * r[k];
            double by = c[jj] * r[jj] + c[k] * r[k];
            if (jj > 0) {
                bx -= w->p11[jj - 1] * yx + w->p21[jj - 1] * yy;
                by -= w->p12[jj - 1] * yx + w->p22[jj - 1] * yy;
            }
            yx = bx;
            yy = by;
            w->wx[jj] = w->i11[jj] * bx + w->i12[jj] * by;
            w->wy[jj] = w->i12[jj] * bx + w->i22[jj] * by;
        }
    }
}

/* Back substitution z_j = w_j - P_j z_{j+1} (z_{n-1} = 0), and with it
 * theta''_{j+1} = (r - S A^T zx - C A^T zy)_{j+1} / J, into ddth[0..n-1]. */
static void pass_back(const fast_ws_t *w, double *ddth)
{
    const double *s = w->s, *c = w->c, *r = w->r;
    const double Jinv = w->Jinv;
    double zx = 0.0, zy = 0.0; /* z_{j+1} */
    int j;
    for (j = w->nj - 1; j >= 0; j--) {
        const double nx = w->wx[j] - (w->p11[j] * zx + w->p12[j] * zy);
        const double ny = w->wy[j] - (w->p21[j] * zx + w->p22[j] * zy);
        ddth[j + 1] = (r[j + 1] - s[j + 1] * (nx + zx) - c[j + 1] * (ny + zy)) * Jinv;
        zx = nx;
        zy = ny;
    }
    ddth[0] = (r[0] - s[0] * zx - c[0] * zy) * Jinv;
}

/* The contacts of world wd (model_internal.h) from the link velocity sums
 * of pass_sums; the centres are made there (out of line: the solver's own
 * loops stay as they are without a world). */
static SNAKE_MODEL__NOINLINE void pass_contacts(const fast_ws_t *w, const snake_world_t *wd,
                                                const snake_model__verlet_t *vl, const double *x,
                                                double *fx, double *fy, double *tau)
{
    snake_model__links_t lv;
    const int n = w->n;
    lv.n = n;
    lv.l = w->l;
    lv.mx = w->mx;
    lv.my = w->my;
    lv.px = x[n];
    lv.py = x[n + 1];
    lv.dpx = x[2 * n + 2];
    lv.dpy = x[2 * n + 3];
    lv.s = w->s;
    lv.c = w->c;
    lv.om = x + n + 2;
    lv.ex = w->ex;
    lv.ey = w->ey;
    snake_model__world_link_forces(wd, vl, &lv, fx, fy, tau);
}

/* The solver; with a world (wd not NULL) its contact forces join ext's
 * place (ext is then NULL). */
static snake_status_t fast_solve(const snake_model_params_t *p, const double *x, const double *u,
                                 const snake_model__ext_t *ext, const snake_world_t *wd,
                                 const snake_model__verlet_t *vl, double *dx)
{
    const int n = p->n;
    const snake_model__friction_coef_t fc = snake_model__friction_coef(p);
    const double *dth = x + n + 2;
    const double dpx = x[2 * n + 2], dpy = x[2 * n + 3];
    double cfx[MAXN], cfy[MAXN], ctau[MAXN];
    snake_model__ext_t cext;
    fast_ws_t w;
    snake_status_t st;
    int k;

    if (n < 2 || n > MAXN) { /* (checked already; tells the compiler the loops run) */
        return SNAKE_E_RANGE;
    }
    w.n = n;
    w.nj = n - 1;
    w.l = p->l;
    w.ml2 = p->m * p->l * p->l;
    w.a = p->J / w.ml2;
    w.Jinv = 1.0 / p->J;
    if (ext != NULL && ext->s != NULL && ext->c != NULL) {
        for (k = 0; k < n; k++) {
            w.s[k] = ext->s[k];
            w.c[k] = ext->c[k];
        }
    } else {
        snake_model__sincos(n, x, w.s, w.c);
    }
    pass_sums(&w, dth);
    if (wd != NULL) {
        pass_contacts(&w, wd, vl, x, cfx, cfy, ctau);
        cext.fx = cfx;
        cext.fy = cfy;
        cext.tau = ctau;
        cext.s = cext.c = NULL;
        ext = &cext;
    }
    st = pass_friction_factor(&w, &fc, ext, dpx, dpy);
    if (st != SNAKE_OK) {
        return st;
    }
    pass_forward(&w, u, ext != NULL ? ext->tau : NULL);
    pass_back(&w, dx + n + 2);
    for (k = 0; k < n; k++) {
        dx[k] = dth[k];
    }
    dx[n] = dpx;
    dx[n + 1] = dpy;
    dx[2 * n + 2] = w.sumfx / ((double)n * p->m);
    dx[2 * n + 3] = w.sumfy / ((double)n * p->m);
    return SNAKE_OK;
}

snake_status_t snake_model__rhs_fast(const snake_model_params_t *p, const double *x,
                                     const double *u, const snake_model__ext_t *ext, double *dx)
{
    return fast_solve(p, x, u, ext, NULL, NULL, dx);
}

snake_status_t snake_model__rhs_fast_world(const snake_model_params_t *p, const snake_world_t *w,
                                           const snake_model__verlet_t *vl, const double *x,
                                           const double *u, double *dx)
{
    return fast_solve(p, x, u, NULL, w, vl, dx);
}
