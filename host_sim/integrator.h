/*
 * integrator.h - fixed-step explicit integrators for the snake model.
 *
 *   SNAKE_INT_ODE3  Bogacki-Shampine 3rd order, 3 stages (Matlab's fixed-step
 *                   ode3, the paper's solver):
 *                     k1 = f(t, x), k2 = f(t + h/2, x + h/2 k1),
 *                     k3 = f(t + 3h/4, x + 3h/4 k2),
 *                     x+ = x + h (2/9 k1 + 1/3 k2 + 4/9 k3)
 *   SNAKE_INT_RK4   classic Runge-Kutta 4th order, 4 stages.
 *
 * The joint torques u (N-1) are held constant over the step (zero-order hold
 * from the controller). xout may be the same array as x. On error xout is
 * left unchanged. Statuses are those of model.h; SNAKE_SIM_E_NONFINITE also
 * reports h not finite or <= 0, and a step whose result is not finite
 * (divergence).
 */
#ifndef SNAKE_SIM_INTEGRATOR_H
#define SNAKE_SIM_INTEGRATOR_H

#include "model.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { SNAKE_INT_ODE3 = 0, SNAKE_INT_RK4 = 1 };

/* Recommended physics step (s) for the default model (Coulomb friction,
 * eps = SNAKE_SIM_DEFAULT_COULOMB_EPS) with the recommended joint gains
 * below; from the convergence study in README.md. With the 10 ms control
 * period this is SNAKE_SIM_DEFAULT_SUBSTEPS substeps. */
#define SNAKE_SIM_DEFAULT_SUBSTEPS 10
#define SNAKE_SIM_DEFAULT_PHYSICS_STEP (0.01 / SNAKE_SIM_DEFAULT_SUBSTEPS)

/* Recommended joint PD gains (N m/rad, N m s/rad) for the default robot. */
#define SNAKE_SIM_DEFAULT_KP 20.0
#define SNAKE_SIM_DEFAULT_KD 0.15

/* One step of size h from (t, x) to xout. */
int snake_integrate_step(int method, const snake_model_params_t *p, double t,
                         const double *x, const double *u, double h, double *xout);

/* Advances by h (one control period) in k >= 1 equal substeps of h/k, with
 * u held over all of them. k = 1 is snake_integrate_step. */
int snake_integrate_substeps(int method, const snake_model_params_t *p, double t,
                             const double *x, const double *u, double h, int k,
                             double *xout);

/* Number of right-hand side evaluations per step (3 or 4), or -1. */
int snake_integrator_stages(int method);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_SIM_INTEGRATOR_H */
