/* SPDX-License-Identifier: MIT
 * model.h - planar snake robot dynamics ("model (1)" of the paper, the model
 * of Liljebaeck et al., Snake Robots, Springer 2013, ch. 2), in double
 * precision, for the host simulator.
 *
 * Conventions (fixed for the whole project):
 *   - N links; link 1 is the TAIL, link N the HEAD; joint i (1..N-1) joins
 *     links i and i+1; joint angle phi_i = theta_i - theta_{i+1}.
 *   - Angles counter-clockwise positive from the global x axis; SI units.
 *   - Book convention for the links: every link has length 2l, i.e. `l` in
 *     the parameters is the HALF length (default l = 0.1 m, a 0.2 m link),
 *     mass m, moment of inertia J about its centre (default m l^2 / 3).
 *   - Heading theta_bar = mean of theta.
 *
 * State vector x, length SNAKE_SIM_STATE_LEN(N) = 2N + 4:
 *   x[0 .. N-1]        theta_1 .. theta_N      (link angles, rad)
 *   x[N], x[N+1]       p_x, p_y                (centre of mass, m)
 *   x[N+2 .. 2N+1]     dtheta_1 .. dtheta_N    (rad/s)
 *   x[2N+2], x[2N+3]   dp_x, dp_y              (m/s)
 * All zeros is the robot lying straight along +x, head at +x, at rest, with
 * its centre of mass at the origin.
 *
 * Input u: the N-1 joint torques (N m); u_i acts on links i (+) and i+1 (-),
 * i.e. the generalised force is D^T u.
 *
 * Equations of motion, with A, D the (N-1) x N sum/difference matrices,
 * K = A^T (D D^T)^-1 D, V = A^T (D D^T)^-1 A:
 *   M(theta) theta'' + W(theta) theta'^2 - l S K f_x + l C K f_y = D^T u
 *   N m p'' = [sum f_x, sum f_y]
 *   M = J I + m l^2 (S V S + C V C),  W = m l^2 (S V C - C V S)
 * with f_x, f_y the ground friction forces on the link centres (below).
 *
 * Two solvers for theta'' (params.solver):
 *   SNAKE_SOLVER_FAST  (default) O(N): the (D D^T)^-1 products are done
 *     as running sums (D^T (D D^T)^-1 is the pseudo-inverse of D, and
 *     (D D^T)^-1 D f the running sum of f - mean(f)), and M^-1 is applied
 *     through the Woodbury identity M = J I + m l^2 G^T T^-1 G, G = [A S; A C],
 *     T = diag(D D^T, D D^T), which leaves one symmetric positive definite
 *     block-tridiagonal (2x2 blocks) solve of size 2(N-1).
 *   SNAKE_SOLVER_DENSE O(N^3): builds K, V, M, W as dense matrices and
 *     solves M theta'' = rhs by Cholesky. Kept as the cross-check. Uses
 *     about 400 kB of stack at N = 128.
 *
 * Ground friction (params.friction), per link, in the link frame
 * (t along the link, n normal to it), v_t, v_n the link-centre velocity:
 *   SNAKE_FRICTION_VISCOUS: f_t = -c_t v_t,  f_n = -c_n v_n
 *   SNAKE_FRICTION_COULOMB: f_t = -m g mu_t sgn_eps(v_t),
 *                           f_n = -m g mu_n sgn_eps(v_n)
 *   The discontinuous sgn is REGULARISED:
 *       sgn_eps(v) = v / sqrt(v^2 + eps^2),   eps = params.coulomb_eps (m/s)
 *   (smooth, odd, |sgn_eps| < 1, and equal to sgn(v) to within 1 % for
 *   |v| > 7 eps). coulomb_eps = 0 gives the exact sgn with sgn(0) = 0.
 *   Default eps: SNAKE_SIM_DEFAULT_COULOMB_EPS = 1e-3 m/s. Measured (N = 10,
 *   10 s of lateral undulation, converged step): distance 2.6086 m against
 *   2.6083 m with the exact sgn, heading within 0.2 deg; eps = 1e-2 loses
 *   1.2 %, eps = 0.1 loses 21 % (`make model-study`, README).
 *
 * Nothing in this module allocates memory; all work arrays are on the stack
 * and sized by SNAKE_SIM_MAX_LINKS. Every function is reentrant.
 */
#ifndef SNAKE_SIM_MODEL_H
#define SNAKE_SIM_MODEL_H

#include "snake/status.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef SNAKE_SIM_MAX_LINKS
#define SNAKE_SIM_MAX_LINKS 128
#endif
#if SNAKE_SIM_MAX_LINKS < 64
#error "SNAKE_SIM_MAX_LINKS must be at least 64"
#endif

#define SNAKE_SIM_STATE_LEN(n) (2 * (n) + 4)
#define SNAKE_SIM_MAX_STATE    SNAKE_SIM_STATE_LEN(SNAKE_SIM_MAX_LINKS)

/* Default regularisation of sgn in the Coulomb law (m/s). */
#define SNAKE_SIM_DEFAULT_COULOMB_EPS 1e-3

/* Status: every fallible function returns a snake_status_t
 * (firmware/include/snake/status.h), and on failure leaves its outputs
 * unchanged:
 *   SNAKE_OK           success
 *   SNAKE_E_NULL       a required pointer is NULL
 *   SNAKE_E_RANGE      N outside [2, SNAKE_SIM_MAX_LINKS], a bad enum, or a
 *                      finite parameter out of its domain (e.g. l <= 0)
 *   SNAKE_E_NONFINITE  a parameter, the state, the input or the step is NaN/inf
 *                      (or the integrated result diverged)
 *   SNAKE_E_SINGULAR   a factorisation failed (matrix not positive definite) */

enum { SNAKE_FRICTION_COULOMB = 0, SNAKE_FRICTION_VISCOUS = 1 };
enum { SNAKE_SOLVER_FAST = 0, SNAKE_SOLVER_DENSE = 1 };

typedef struct {
    int n;              /* number of links, 2 .. SNAKE_SIM_MAX_LINKS */
    double l;           /* HALF link length (m), > 0; the link is 2l long */
    double m;           /* link mass (kg), > 0 */
    double J;           /* link moment of inertia about its centre (kg m^2), > 0 */
    double g;           /* gravity (m/s^2), >= 0 */
    int friction;       /* SNAKE_FRICTION_COULOMB or SNAKE_FRICTION_VISCOUS */
    double mu_t, mu_n;  /* Coulomb coefficients, tangential / normal, >= 0 */
    double c_t, c_n;    /* viscous coefficients (N s/m), tangential / normal, >= 0 */
    double coulomb_eps; /* sgn regularisation (m/s), >= 0; 0 = exact sgn */
    int solver;         /* SNAKE_SOLVER_FAST (default) or SNAKE_SOLVER_DENSE */
} snake_model_params_t;

/* Defaults for n links: l = 0.1, m = 1, J = m l^2/3, g = 9.81, Coulomb with
 * mu_t = 0.1, mu_n = 1 (the paper's lateral undulation case), c_t = 0.5,
 * c_n = 3 (used when friction is switched to viscous), coulomb_eps =
 * SNAKE_SIM_DEFAULT_COULOMB_EPS, fast solver. Returns SNAKE_E_NULL, or
 * SNAKE_E_RANGE (n out of range; *p is still filled in), or SNAKE_OK. */
snake_status_t snake_model_params_default(snake_model_params_t *p, int n);

/* Checks every field; SNAKE_OK or the first error found (NaN/inf in any
 * field: SNAKE_E_NONFINITE, before any range check). */
snake_status_t snake_model_params_check(const snake_model_params_t *p);

/* A short English text for a status code (never NULL). */
const char *snake_model_strerror(snake_status_t status);

/* dx = f(t, x, u): the state derivative of model (1). t is unused (the model
 * is time invariant) but kept for the integrator's sake. x (2N+4), u (N-1),
 * dx (2N+4); dx must not overlap x. On error dx is left unchanged.
 * Errors: SNAKE_E_NULL, SNAKE_E_RANGE / SNAKE_E_NONFINITE (bad params),
 * SNAKE_E_NONFINITE (x or u not finite), SNAKE_E_SINGULAR (a factorisation
 * failed). */
snake_status_t snake_model_rhs(const snake_model_params_t *p, double t, const double *x,
                               const double *u, double *dx);

/* Friction forces on the link centres (global frame), fx[N], fy[N], by the
 * law above (the one both solvers use, model_internal.h). */
snake_status_t snake_model_friction(const snake_model_params_t *p, const double *x, double *fx,
                                    double *fy);

/* Link centre positions X[N], Y[N] (either may be NULL). */
snake_status_t snake_model_positions(const snake_model_params_t *p, const double *x, double *X,
                                     double *Y);

/* Link centre velocities dX[N], dY[N] (either may be NULL). */
snake_status_t snake_model_velocities(const snake_model_params_t *p, const double *x, double *dX,
                                      double *dY);

/* Joint angles phi[N-1] and joint speeds dphi[N-1] (either may be NULL). */
snake_status_t snake_model_joint_angles(const snake_model_params_t *p, const double *x, double *phi,
                                        double *dphi);

/* Heading theta_bar = mean(theta). Returns NaN on a NULL pointer or bad n. */
double snake_model_heading(const snake_model_params_t *p, const double *x);

/* Kinetic energy 1/2 m sum(dX^2 + dY^2) + 1/2 J sum(dtheta^2) (J).
 * Returns NaN on bad input. */
double snake_model_kinetic_energy(const snake_model_params_t *p, const double *x);

/* Linear momentum of the whole robot, N m dp (kg m/s), into P[2]. */
snake_status_t snake_model_momentum(const snake_model_params_t *p, const double *x, double P[2]);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_SIM_MODEL_H */
