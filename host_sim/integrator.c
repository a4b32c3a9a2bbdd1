/*
 * integrator.c - fixed-step ode3 (Bogacki-Shampine) and RK4 for model (1).
 * No heap: stage vectors are on the stack, sized by SNAKE_SIM_MAX_STATE.
 */
#include "integrator.h"
#include "model_internal.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

int snake_integrator_stages(int method)
{
    switch (method) {
    case SNAKE_INT_ODE3: return 3;
    case SNAKE_INT_RK4: return 4;
    default: return -1;
    }
}

/* A stage's right-hand side; a failure on a non-finite stage state is
 * divergence (E_NONFINITE), whatever the solver made of it. */
static int stage(const snake_model_params_t *p, const double *y, const double *u, double *k, int ns)
{
    int st = snake_model__rhs_unchecked(p, y, u, k);
    if (st != SNAKE_SIM_OK && !snake_model__all_finite(y, ns)) {
        return SNAKE_SIM_E_NONFINITE;
    }
    return st;
}

static int step_core(int method, const snake_model_params_t *p, double t, const double *x,
                     const double *u, double h, double *xnew)
{
    double k1[SNAKE_SIM_MAX_STATE], k2[SNAKE_SIM_MAX_STATE], k3[SNAKE_SIM_MAX_STATE];
    double k4[SNAKE_SIM_MAX_STATE], y[SNAKE_SIM_MAX_STATE];
    const int ns = SNAKE_SIM_STATE_LEN(p->n);
    int i, st;

    (void)t; /* model (1) is time invariant; the stage times are t, t + h/2, ... */
    st = stage(p, x, u, k1, ns);
    if (st != SNAKE_SIM_OK) {
        return st;
    }
    if (method == SNAKE_INT_ODE3) {
        for (i = 0; i < ns; i++) {
            y[i] = x[i] + 0.5 * h * k1[i];
        }
        st = stage(p, y, u, k2, ns);
        if (st != SNAKE_SIM_OK) {
            return st;
        }
        for (i = 0; i < ns; i++) {
            y[i] = x[i] + 0.75 * h * k2[i];
        }
        st = stage(p, y, u, k3, ns);
        if (st != SNAKE_SIM_OK) {
            return st;
        }
        for (i = 0; i < ns; i++) {
            xnew[i] = x[i] + h * ((2.0 / 9.0) * k1[i] + (1.0 / 3.0) * k2[i] + (4.0 / 9.0) * k3[i]);
        }
    } else {
        for (i = 0; i < ns; i++) {
            y[i] = x[i] + 0.5 * h * k1[i];
        }
        st = stage(p, y, u, k2, ns);
        if (st != SNAKE_SIM_OK) {
            return st;
        }
        for (i = 0; i < ns; i++) {
            y[i] = x[i] + 0.5 * h * k2[i];
        }
        st = stage(p, y, u, k3, ns);
        if (st != SNAKE_SIM_OK) {
            return st;
        }
        for (i = 0; i < ns; i++) {
            y[i] = x[i] + h * k3[i];
        }
        st = stage(p, y, u, k4, ns);
        if (st != SNAKE_SIM_OK) {
            return st;
        }
        for (i = 0; i < ns; i++) {
            xnew[i] = x[i] + (h / 6.0) * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    if (!snake_model__all_finite(xnew, ns)) {
        return SNAKE_SIM_E_NONFINITE;
    }
    return SNAKE_SIM_OK;
}

static int check_args(int method, const snake_model_params_t *p, const double *x,
                      const double *u, double h, const double *xout)
{
    int st;
    if (method != SNAKE_INT_ODE3 && method != SNAKE_INT_RK4) {
        return SNAKE_SIM_E_RANGE;
    }
    st = snake_model_params_check(p);
    if (st != SNAKE_SIM_OK) {
        return st;
    }
    if (x == NULL || u == NULL || xout == NULL) {
        return SNAKE_SIM_E_NULL;
    }
    if (!isfinite(h) || !(h > 0.0)) {
        return SNAKE_SIM_E_NONFINITE;
    }
    if (!snake_model__all_finite(x, SNAKE_SIM_STATE_LEN(p->n)) ||
        !snake_model__all_finite(u, p->n - 1)) {
        return SNAKE_SIM_E_NONFINITE;
    }
    return SNAKE_SIM_OK;
}

int snake_integrate_step(int method, const snake_model_params_t *p, double t,
                         const double *x, const double *u, double h, double *xout)
{
    double xn[SNAKE_SIM_MAX_STATE];
    int st = check_args(method, p, x, u, h, xout);
    if (st != SNAKE_SIM_OK) {
        return st;
    }
    st = step_core(method, p, t, x, u, h, xn);
    if (st != SNAKE_SIM_OK) {
        return st;
    }
    memcpy(xout, xn, sizeof(double) * (size_t)SNAKE_SIM_STATE_LEN(p->n));
    return SNAKE_SIM_OK;
}

int snake_integrate_substeps(int method, const snake_model_params_t *p, double t,
                             const double *x, const double *u, double h, int k,
                             double *xout)
{
    double xa[SNAKE_SIM_MAX_STATE], xb[SNAKE_SIM_MAX_STATE];
    double hs;
    int i, st = check_args(method, p, x, u, h, xout);
    if (st != SNAKE_SIM_OK) {
        return st;
    }
    if (k < 1) {
        return SNAKE_SIM_E_RANGE;
    }
    hs = h / (double)k;
    memcpy(xa, x, sizeof(double) * (size_t)SNAKE_SIM_STATE_LEN(p->n));
    for (i = 0; i < k; i++) {
        st = step_core(method, p, t + (double)i * hs, xa, u, hs, xb);
        if (st != SNAKE_SIM_OK) {
            return st;
        }
        memcpy(xa, xb, sizeof(double) * (size_t)SNAKE_SIM_STATE_LEN(p->n));
    }
    memcpy(xout, xa, sizeof(double) * (size_t)SNAKE_SIM_STATE_LEN(p->n));
    return SNAKE_SIM_OK;
}
