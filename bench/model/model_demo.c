/* SPDX-License-Identifier: MIT */
/* model_demo.c - serpenoid references + joint PD, see model_demo.h. */
#include "model_demo.h"
#include "integrator.h"

#include <math.h>
#include <stddef.h>

#define DEG (3.14159265358979323846 / 180.0)

void snake_demo_ctrl_default(snake_demo_ctrl_t *c)
{
    if (c == NULL) {
        return;
    }
    c->alpha = 30.0 * DEG;
    c->omega = 70.0 * DEG;
    c->delta = 40.0 * DEG;
    c->offset = 0.0;
    c->kp = SNAKE_SIM_DEFAULT_KP;
    c->kd = SNAKE_SIM_DEFAULT_KD;
}

snake_status_t snake_demo_refs(const snake_demo_ctrl_t *c, int n_joints, double t, double *ref)
{
    int j;
    if (c == NULL || ref == NULL) {
        return SNAKE_E_NULL;
    }
    if (n_joints < 1 || n_joints > SNAKE_SIM_MAX_LINKS - 1) {
        return SNAKE_E_RANGE;
    }
    {
        /* sin(omega t + j delta) by rotating (sin, cos) by delta per joint:
         * two sin/cos pairs per call instead of N-1 sines (the drift is a
         * few ulp per joint). */
        const double cd = cos(c->delta), sd = sin(c->delta);
        double sn = sin(c->omega * t), cs = cos(c->omega * t);
        for (j = 0; j < n_joints; j++) {
            const double sn1 = sn * cd + cs * sd;
            ref[j] = c->alpha * sn + c->offset;
            cs = cs * cd - sn * sd;
            sn = sn1;
        }
    }
    return SNAKE_OK;
}

snake_status_t snake_demo_torques(const snake_demo_ctrl_t *c, const snake_model_params_t *p,
                                  double t, const double *x, double *u)
{
    double ref[SNAKE_SIM_MAX_LINKS];
    int j, n;
    snake_status_t st = snake_model_params_check(p);
    if (st != SNAKE_OK) {
        return st;
    }
    if (c == NULL || x == NULL || u == NULL) {
        return SNAKE_E_NULL;
    }
    n = p->n;
    (void)snake_demo_refs(c, n - 1, t, ref);
    for (j = 0; j < n - 1; j++) {
        const double phi = x[j] - x[j + 1];
        const double dphi = x[n + 2 + j] - x[n + 3 + j];
        u[j] = c->kp * (ref[j] - phi) - c->kd * dphi;
    }
    return SNAKE_OK;
}

snake_status_t snake_demo_run(const snake_demo_ctrl_t *c, const snake_model_params_t *p, int method,
                              double dt_ctrl, int substeps, long periods, double *x)
{
    double u[SNAKE_SIM_MAX_LINKS];
    long i;
    for (i = 0; i < periods; i++) {
        const double t = (double)i * dt_ctrl;
        snake_status_t st = snake_demo_torques(c, p, t, x, u);
        if (st != SNAKE_OK) {
            return st;
        }
        st = snake_integrate_substeps(method, p, t, x, u, dt_ctrl, substeps, x);
        if (st != SNAKE_OK) {
            return st;
        }
    }
    return SNAKE_OK;
}
