/* SPDX-License-Identifier: MIT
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
 * left unchanged. Statuses are those of model.h (snake_status_t);
 * SNAKE_E_RANGE also reports an unknown method or k < 1, SNAKE_E_NONFINITE
 * h not finite or <= 0, and a step whose result is not finite (divergence).
 */
#ifndef SNAKE_SIM_INTEGRATOR_H
#define SNAKE_SIM_INTEGRATOR_H

#include "model.h"
#include "world.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { SNAKE_INT_ODE3 = 0, SNAKE_INT_RK4 = 1 };

/* Recommended physics step for the default model (Coulomb friction,
 * eps = SNAKE_SIM_DEFAULT_COULOMB_EPS) with the recommended joint gains:
 * 10 substeps of the 10 ms control period, a 1 ms physics step. From `make
 * model-study` (N = 10, mu_t = 0.1, mu_n = 1, 10 s, serpenoid + PD), ode3:
 * distance 2.6069 m at 1 ms vs 2.6086 m converged (-0.07 %), heading
 * within 0.13 deg; at 10 ms (1 substep) the same run gives 2.2389 m (-14 %).
 * Stable for eps down to 0 (exact sgn); RK4 needs the same step (the
 * friction kink, not the order, limits the accuracy). */
#define SNAKE_SIM_DEFAULT_SUBSTEPS 10

/* Recommended joint PD gains (N m/rad, N m s/rad) for the default robot
 * with the torque held over 10 ms (zero-order hold). The stiffest mode
 * (zig-zag of alternate joints) has phi'' = -lambda u with lambda = 1/J_eff
 * ~ 1130..1200 (kg m^2)^-1 for N = 10..100; the sampled loop is stable only
 * for kd < 2 / (lambda T) ~ 0.167 whatever the physics step, and for
 * kp = 20 only for kd in [0.10, 0.166] (spectral radius 0.63 at 0.15).
 * kd = 0.2 sits past that limit: the zig-zag mode then chatters at the
 * Nyquist rate, held only by friction (peak |u| 17 N m instead of 11). */
#define SNAKE_SIM_DEFAULT_KP 20.0
#define SNAKE_SIM_DEFAULT_KD 0.15

/* One step of size h from (t, x) to xout. */
snake_status_t snake_integrate_step(int method, const snake_model_params_t *p, double t,
                                    const double *x, const double *u, double h, double *xout);

/* Advances by h (one control period) in k >= 1 equal substeps of h/k, with
 * u held over all of them. k = 1 is snake_integrate_step. */
snake_status_t snake_integrate_substeps(int method, const snake_model_params_t *p, double t,
                                        const double *x, const double *u, double h, int k,
                                        double *xout);

/* snake_integrate_substeps in world w (world.h; NULL: flat ground). The
 * world is assumed checked by snake_world_init. */
snake_status_t snake_integrate_substeps_world(int method, const snake_model_params_t *p,
                                              const snake_world_t *w, double t, const double *x,
                                              const double *u, double h, int k, double *xout);

/* Number of right-hand side evaluations per step (3 or 4), or -1. */
int snake_integrator_stages(int method);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_SIM_INTEGRATOR_H */
