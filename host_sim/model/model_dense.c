/* SPDX-License-Identifier: MIT
 * model_dense.c - the dense O(N^3) right-hand side of model (1), kept as the
 * cross-check of the O(N) path in model_fast.c: K, V, M, W are built as full
 * matrices from A and D, and M theta'' = rhs is solved by Cholesky.
 * About 5 N^2 doubles of stack (655 kB at N = 128).
 */
#include "model_internal.h"

#include <math.h>
#include <stddef.h>

#define MAXN SNAKE_SIM_MAX_LINKS

typedef double mat_t[MAXN][MAXN];

/* Entries of A and D ((n-1) x n, 0-based joint j, link k). */
static double A_(int j, int k)
{
    return (k == j || k == j + 1) ? 1.0 : 0.0;
}
static double D_(int j, int k)
{
    return (k == j) ? 1.0 : ((k == j + 1) ? -1.0 : 0.0);
}

/* In-place Cholesky of the leading n x n block (lower triangle). */
static snake_status_t cholesky(int n, mat_t a)
{
    int i, j, k;
    for (j = 0; j < n; j++) {
        double d = a[j][j];
        for (k = 0; k < j; k++) {
            d -= a[j][k] * a[j][k];
        }
        if (!(d > 0.0)) {
            return SNAKE_E_SINGULAR;
        }
        d = sqrt(d);
        a[j][j] = d;
        for (i = j + 1; i < n; i++) {
            double v = a[i][j];
            for (k = 0; k < j; k++) {
                v -= a[i][k] * a[j][k];
            }
            a[i][j] = v / d;
        }
    }
    return SNAKE_OK;
}

/* Solves L L^T y = b in place (b of length n). */
static void chol_solve(int n, mat_t L, double *b)
{
    int i, k;
    for (i = 0; i < n; i++) {
        double v = b[i];
        for (k = 0; k < i; k++) {
            v -= L[i][k] * b[k];
        }
        b[i] = v / L[i][i];
    }
    for (i = n - 1; i >= 0; i--) {
        double v = b[i];
        for (k = i + 1; k < n; k++) {
            v -= L[k][i] * b[k];
        }
        b[i] = v / L[i][i];
    }
}

/* out = A^T (D D^T)^-1 M for M = A_ or D_, column by column through the
 * Cholesky factor L of D D^T; col and X are scratch. */
static void at_qinv(int n, mat_t L, double (*M)(int, int), double *col, mat_t X, mat_t out)
{
    const int nj = n - 1;
    int i, j, k;
    for (k = 0; k < n; k++) {
        for (j = 0; j < nj; j++) {
            col[j] = M(j, k);
        }
        chol_solve(nj, L, col);
        for (j = 0; j < nj; j++) {
            X[j][k] = col[j];
        }
    }
    for (i = 0; i < n; i++) {
        for (k = 0; k < n; k++) {
            double v = 0.0;
            for (j = 0; j < nj; j++) {
                v += A_(j, i) * X[j][k];
            }
            out[i][k] = v;
        }
    }
}

/* The operators of model (1) for n links: L = chol(D D^T) (X scratch),
 * V = A^T (D D^T)^-1 A, K = A^T (D D^T)^-1 D. */
static snake_status_t dense_operators(int n, mat_t L, mat_t X, mat_t V, mat_t K, double *col)
{
    const int nj = n - 1;
    int i, j, k;
    snake_status_t st;
    for (i = 0; i < nj; i++) {
        for (j = 0; j < nj; j++) {
            double v = 0.0;
            for (k = 0; k < n; k++) {
                v += D_(i, k) * D_(j, k);
            }
            L[i][j] = v;
        }
    }
    st = cholesky(nj, L);
    if (st != SNAKE_OK) {
        return st;
    }
    at_qinv(n, L, A_, col, X, V); /* V = A^T (D D^T)^-1 A */
    at_qinv(n, L, D_, col, X, K); /* K = A^T (D D^T)^-1 D */
    return SNAKE_OK;
}

snake_status_t snake_model__rhs_dense(const snake_model_params_t *p, const double *x,
                                      const double *u, const snake_model__ext_t *ext, double *dx)
{
    mat_t L, X, V, K, M;
    double s[MAXN], c[MAXN], col[MAXN], a1[MAXN], a2[MAXN];
    double vx[MAXN], vy[MAXN], fx[MAXN], fy[MAXN], r[MAXN];
    const int n = p->n, nj = n - 1;
    const double l = p->l, ml2 = p->m * l * l;
    const double *dth = x + n + 2;
    double sumfx = 0.0, sumfy = 0.0;
    int i, j, k;
    snake_status_t st;

    snake_model__sincos(n, x, s, c);
    st = dense_operators(n, L, X, V, K, col);
    if (st != SNAKE_OK) {
        return st;
    }
    /* Link velocities: dX = l K^T S dth + dpx, dY = -l K^T C dth + dpy */
    for (k = 0; k < n; k++) {
        double v1 = 0.0, v2 = 0.0;
        for (i = 0; i < n; i++) {
            v1 += K[i][k] * s[i] * dth[i];
            v2 += K[i][k] * c[i] * dth[i];
        }
        vx[k] = l * v1 + x[2 * n + 2];
        vy[k] = -l * v2 + x[2 * n + 3];
    }
    snake_model__friction_law(p, s, c, vx, vy, fx, fy);
    if (ext != NULL) {
        for (k = 0; k < n; k++) {
            fx[k] += ext->fx[k];
            fy[k] += ext->fy[k];
        }
    }

    /* r = D^T u - W dth^2 + l S K fx - l C K fy,
     * W = m l^2 (S V C - C V S) */
    for (i = 0; i < n; i++) {
        double wv = 0.0, kfx = 0.0, kfy = 0.0, dtu = 0.0;
        for (k = 0; k < n; k++) {
            const double Wik = ml2 * (s[i] * V[i][k] * c[k] - c[i] * V[i][k] * s[k]);
            wv += Wik * dth[k] * dth[k];
            kfx += K[i][k] * fx[k];
            kfy += K[i][k] * fy[k];
        }
        for (j = 0; j < nj; j++) {
            dtu += D_(j, i) * u[j];
        }
        r[i] = dtu - wv + l * s[i] * kfx - l * c[i] * kfy + (ext != NULL ? ext->tau[i] : 0.0);
        sumfx += fx[i];
        sumfy += fy[i];
    }
    /* M = J I + m l^2 (S V S + C V C), then Cholesky */
    for (i = 0; i < n; i++) {
        for (k = 0; k < n; k++) {
            M[i][k] = ml2 * (s[i] * V[i][k] * s[k] + c[i] * V[i][k] * c[k]) + (i == k ? p->J : 0.0);
        }
    }
    st = cholesky(n, M);
    if (st != SNAKE_OK) {
        return st;
    }
    for (k = 0; k < n; k++) {
        a1[k] = r[k];
    }
    chol_solve(n, M, a1);
    for (k = 0; k < n; k++) {
        a2[k] = dth[k];
    }
    for (k = 0; k < n; k++) {
        dx[k] = a2[k];
        dx[n + 2 + k] = a1[k];
    }
    dx[n] = x[2 * n + 2];
    dx[n + 1] = x[2 * n + 3];
    dx[2 * n + 2] = sumfx / ((double)n * p->m);
    dx[2 * n + 3] = sumfy / ((double)n * p->m);
    return SNAKE_OK;
}
