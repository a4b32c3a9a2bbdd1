/* SPDX-License-Identifier: MIT
 * test_model.c - Unity tests of the host simulator's snake model
 * (host_sim/model/model.h) and its integrators (host_sim/model/integrator.h).
 */
#include "unity.h"

#include "integrator.h"
#include "model.h"
#include "model_demo.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define NS SNAKE_SIM_MAX_STATE
#define PI 3.14159265358979323846

void setUp(void)
{
}
void tearDown(void)
{
}

/* ---- small deterministic random generator ---- */
static unsigned long long rng_state = 88172645463325252ULL;
static double urand(void) /* in [-1, 1) */
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return (double)(rng_state >> 11) / 4503599627370496.0 - 1.0;
}

static void random_state(int n, double *x, double *u)
{
    int k;
    for (k = 0; k < n; k++) {
        x[k] = PI * urand();          /* any link angles */
        x[n + 2 + k] = 3.0 * urand(); /* rad/s */
    }
    x[n] = urand();
    x[n + 1] = urand();
    x[2 * n + 2] = 0.5 * urand();
    x[2 * n + 3] = 0.5 * urand();
    for (k = 0; k < n - 1; k++) {
        u[k] = 2.0 * urand();
    }
}

static double max_abs(const double *v, int n)
{
    double m = 0.0;
    int i;
    for (i = 0; i < n; i++) {
        if (fabs(v[i]) > m) {
            m = fabs(v[i]);
        }
    }
    return m;
}

static snake_model_params_t params(int n, int friction)
{
    snake_model_params_t p;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_model_params_default(&p, n));
    p.friction = friction;
    return p;
}

/* ------------------------------------------------------------------ */

static void test_defaults_are_the_documented_robot(void)
{
    snake_model_params_t p;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_model_params_default(&p, 10));
    TEST_ASSERT_EQUAL_INT(10, p.n);
    TEST_ASSERT_EQUAL_DOUBLE(0.1, p.l);
    TEST_ASSERT_EQUAL_DOUBLE(1.0, p.m);
    TEST_ASSERT_DOUBLE_WITHIN(1e-15, 0.01 / 3.0, p.J);
    TEST_ASSERT_EQUAL_INT(SNAKE_FRICTION_COULOMB, p.friction);
    TEST_ASSERT_EQUAL_DOUBLE(0.1, p.mu_t);
    TEST_ASSERT_EQUAL_DOUBLE(1.0, p.mu_n);
    TEST_ASSERT_EQUAL_INT(SNAKE_SOLVER_FAST, p.solver);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_model_params_check(&p));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_model_params_default(&p, 1));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_model_params_default(NULL, 10));
    TEST_ASSERT_TRUE(SNAKE_SIM_MAX_LINKS >= 100);
}

static void test_invalid_params_are_rejected(void)
{
    snake_model_params_t p, q;
    double x[NS] = {0}, u[NS] = {0}, dx[NS];
    snake_model_params_default(&p, 10);

    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_model_params_check(NULL));
    q = p;
    q.n = 1;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_model_params_check(&q));
    q = p;
    q.n = SNAKE_SIM_MAX_LINKS + 1;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_model_params_check(&q));
    q = p;
    q.n = SNAKE_SIM_MAX_LINKS;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_model_params_check(&q));
    q = p;
    q.friction = 7;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_model_params_check(&q));
    q = p;
    q.solver = -1;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_model_params_check(&q));
    q = p;
    q.l = 0.0;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_model_params_check(&q));
    q = p;
    q.l = NAN;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_model_params_check(&q));
    q = p;
    q.m = -1.0;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_model_params_check(&q));
    q = p;
    q.J = 0.0;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_model_params_check(&q));
    q = p;
    q.J = INFINITY;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_model_params_check(&q));
    q = p;
    q.mu_n = NAN;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_model_params_check(&q));
    q = p;
    q.c_t = -0.1;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_model_params_check(&q));
    q = p;
    q.coulomb_eps = -1e-3;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_model_params_check(&q));
    q = p;
    q.g = NAN;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_model_params_check(&q));

    /* rhs reports the same, and leaves dx alone */
    dx[0] = 123.0;
    q = p;
    q.l = -0.1;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_model_rhs(&q, 0.0, x, u, dx));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_model_rhs(&p, 0.0, NULL, u, dx));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_model_rhs(&p, 0.0, x, NULL, dx));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_model_rhs(&p, 0.0, x, u, NULL));
    x[3] = NAN;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_model_rhs(&p, 0.0, x, u, dx));
    x[3] = 0.0;
    u[8] = INFINITY;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_model_rhs(&p, 0.0, x, u, dx));
    TEST_ASSERT_EQUAL_DOUBLE(123.0, dx[0]);

    TEST_ASSERT_NOT_NULL(snake_model_strerror(SNAKE_E_SINGULAR));
    TEST_ASSERT_TRUE(
        strcmp(snake_model_strerror(SNAKE_E_NONFINITE), snake_model_strerror(SNAKE_E_RANGE)) != 0);
    TEST_ASSERT_EQUAL_STRING("unknown status", snake_model_strerror(SNAKE_E_FULL));
    TEST_ASSERT_TRUE(isnan(snake_model_heading(&q, x)));
    TEST_ASSERT_TRUE(isnan(snake_model_kinetic_energy(&q, x)));
}

static void test_integrator_rejects_bad_arguments(void)
{
    snake_model_params_t p = params(5, SNAKE_FRICTION_VISCOUS);
    double x[NS] = {0}, u[NS] = {0}, xo[NS];
    xo[0] = 7.0;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_integrate_step(9, &p, 0, x, u, 0.01, xo));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE,
                          snake_integrate_step(SNAKE_INT_ODE3, &p, 0, x, u, 0.0, xo));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE,
                          snake_integrate_step(SNAKE_INT_RK4, &p, 0, x, u, NAN, xo));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE,
                          snake_integrate_substeps(SNAKE_INT_ODE3, &p, 0, x, u, 0.01, 0, xo));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL,
                          snake_integrate_step(SNAKE_INT_ODE3, &p, 0, x, u, 0.01, NULL));
    /* a step whose result overflows is reported, not returned */
    u[2] = 1e306;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE,
                          snake_integrate_step(SNAKE_INT_ODE3, &p, 0, x, u, 0.01, xo));
    TEST_ASSERT_EQUAL_DOUBLE(7.0, xo[0]);
    TEST_ASSERT_EQUAL_INT(3, snake_integrator_stages(SNAKE_INT_ODE3));
    TEST_ASSERT_EQUAL_INT(4, snake_integrator_stages(SNAKE_INT_RK4));
    TEST_ASSERT_EQUAL_INT(-1, snake_integrator_stages(2));
}

/* Fast O(N) and dense O(N^3) solutions agree on random states. */
static void test_fast_matches_dense(void)
{
    double x[NS], u[NS], dxf[NS], dxd[NS], diff[NS];
    int n, trial, fr, i;
    double worst = 0.0;
    for (fr = 0; fr < 2; fr++) {
        for (n = 2; n <= 64; n++) {
            for (trial = 0; trial < 3; trial++) {
                snake_model_params_t p =
                    params(n, fr == 0 ? SNAKE_FRICTION_COULOMB : SNAKE_FRICTION_VISCOUS);
                const int ns = SNAKE_SIM_STATE_LEN(n);
                double scale, err;
                random_state(n, x, u);
                p.solver = SNAKE_SOLVER_FAST;
                TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_model_rhs(&p, 0.0, x, u, dxf));
                p.solver = SNAKE_SOLVER_DENSE;
                TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_model_rhs(&p, 0.0, x, u, dxd));
                for (i = 0; i < ns; i++) {
                    diff[i] = dxf[i] - dxd[i];
                }
                scale = max_abs(dxd, ns);
                err = max_abs(diff, ns) / scale;
                if (err > worst) {
                    worst = err;
                }
                TEST_ASSERT_TRUE(scale > 0.0);
                TEST_ASSERT_DOUBLE_WITHIN(1e-10, 0.0, err);
            }
        }
    }
    TEST_ASSERT_TRUE(worst < 1e-10);
}

/* Straight robot at rest with no torque: nothing moves. A torque on one
 * joint of a 2-link robot turns the links in opposite senses. */
static void test_rest_and_simple_torque(void)
{
    snake_model_params_t p = params(8, SNAKE_FRICTION_COULOMB);
    double x[NS] = {0}, u[NS] = {0}, dx[NS];
    int i;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_model_rhs(&p, 0.0, x, u, dx));
    for (i = 0; i < SNAKE_SIM_STATE_LEN(8); i++) {
        TEST_ASSERT_EQUAL_DOUBLE(0.0, dx[i]);
    }
    p = params(2, SNAKE_FRICTION_VISCOUS);
    memset(x, 0, sizeof x);
    u[0] = 1.0;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_model_rhs(&p, 0.0, x, u, dx));
    /* two links in line, at rest: they turn in opposite senses about their
     * own centres (the centres cannot move sideways: momentum), so
     * J theta1'' = u, theta2'' = -theta1''. */
    TEST_ASSERT_TRUE(dx[2 + 2] > 0.0);
    TEST_ASSERT_DOUBLE_WITHIN(1e-12, -dx[2 + 2], dx[2 + 3]);
    TEST_ASSERT_DOUBLE_WITHIN(1e-9, 1.0 / p.J, dx[4]);
    TEST_ASSERT_EQUAL_DOUBLE(0.0, dx[6]);
    TEST_ASSERT_EQUAL_DOUBLE(0.0, dx[7]);
}

/* Link geometry: neighbours meet at their common joint; p is the mean of
 * the link centres; velocities are the time derivative of positions. */
static void test_kinematics(void)
{
    const int n = 12;
    snake_model_params_t p = params(n, SNAKE_FRICTION_VISCOUS);
    double x[NS], u[NS], X[NS], Y[NS], dX[NS], dY[NS], Xp[NS], Yp[NS], Xm[NS], Ym[NS];
    double xp[NS], xm[NS], phi[NS], dphi[NS], sx = 0.0, sy = 0.0;
    const double h = 1e-6;
    int k;
    random_state(n, x, u);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_model_positions(&p, x, X, Y));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_model_velocities(&p, x, dX, dY));
    for (k = 0; k + 1 < n; k++) {
        TEST_ASSERT_DOUBLE_WITHIN(1e-12, p.l * (cos(x[k]) + cos(x[k + 1])), X[k + 1] - X[k]);
        TEST_ASSERT_DOUBLE_WITHIN(1e-12, p.l * (sin(x[k]) + sin(x[k + 1])), Y[k + 1] - Y[k]);
    }
    for (k = 0; k < n; k++) {
        sx += X[k];
        sy += Y[k];
    }
    TEST_ASSERT_DOUBLE_WITHIN(1e-12, x[n], sx / n);
    TEST_ASSERT_DOUBLE_WITHIN(1e-12, x[n + 1], sy / n);
    /* positions along x + h * (dq) */
    for (k = 0; k < SNAKE_SIM_STATE_LEN(n); k++) {
        xp[k] = x[k];
        xm[k] = x[k];
    }
    for (k = 0; k < n + 2; k++) {
        xp[k] += h * x[n + 2 + k];
        xm[k] -= h * x[n + 2 + k];
    }
    snake_model_positions(&p, xp, Xp, Yp);
    snake_model_positions(&p, xm, Xm, Ym);
    for (k = 0; k < n; k++) {
        TEST_ASSERT_DOUBLE_WITHIN(1e-7, (Xp[k] - Xm[k]) / (2 * h), dX[k]);
        TEST_ASSERT_DOUBLE_WITHIN(1e-7, (Yp[k] - Ym[k]) / (2 * h), dY[k]);
    }
    /* straight along +x: the head is at the front */
    memset(x, 0, sizeof x);
    snake_model_positions(&p, x, X, Y);
    TEST_ASSERT_DOUBLE_WITHIN(1e-12, -(n - 1) * p.l, X[0]);
    TEST_ASSERT_DOUBLE_WITHIN(1e-12, (n - 1) * p.l, X[n - 1]);
    /* joint angles and heading */
    random_state(n, x, u);
    snake_model_joint_angles(&p, x, phi, dphi);
    TEST_ASSERT_DOUBLE_WITHIN(1e-15, x[3] - x[4], phi[3]);
    TEST_ASSERT_DOUBLE_WITHIN(1e-15, x[n + 2 + 3] - x[n + 2 + 4], dphi[3]);
    sx = 0.0;
    for (k = 0; k < n; k++) {
        sx += x[k];
    }
    TEST_ASSERT_DOUBLE_WITHIN(1e-15, sx / n, snake_model_heading(&p, x));
    {
        double P[2];
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_model_momentum(&p, x, P));
        TEST_ASSERT_DOUBLE_WITHIN(1e-15, n * p.m * x[2 * n + 2], P[0]);
        TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_model_momentum(&p, x, NULL));
    }
}

/* Power balance, the check that catches sign errors in M, W and the
 * friction terms: dE/dt = dtheta . D^T u + sum(f . v). */
static void test_power_balance(void)
{
    double x[NS], u[NS], dx[NS], xp[NS], xm[NS], fx[NS], fy[NS], vx[NS], vy[NS];
    int fr, n, k;
    const double h = 1e-6;
    for (fr = 0; fr < 2; fr++) {
        for (n = 2; n <= 40; n += 7) {
            snake_model_params_t p =
                params(n, fr == 0 ? SNAKE_FRICTION_COULOMB : SNAKE_FRICTION_VISCOUS);
            const int ns = SNAKE_SIM_STATE_LEN(n);
            double pin = 0.0, dE;
            p.coulomb_eps = 0.05; /* keep the law smooth on the scale h */
            random_state(n, x, u);
            TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_model_rhs(&p, 0.0, x, u, dx));
            for (k = 0; k < ns; k++) {
                xp[k] = x[k] + h * dx[k];
                xm[k] = x[k] - h * dx[k];
            }
            dE =
                (snake_model_kinetic_energy(&p, xp) - snake_model_kinetic_energy(&p, xm)) / (2 * h);
            snake_model_friction(&p, x, fx, fy);
            snake_model_velocities(&p, x, vx, vy);
            for (k = 0; k < n; k++) {
                const double dtu = (k < n - 1 ? u[k] : 0.0) - (k > 0 ? u[k - 1] : 0.0);
                pin += dtu * x[n + 2 + k] + fx[k] * vx[k] + fy[k] * vy[k];
            }
            TEST_ASSERT_DOUBLE_WITHIN(1e-6 * (1.0 + fabs(pin)), pin, dE);
        }
    }
}

static double angular_momentum(const snake_model_params_t *p, const double *x)
{
    double X[NS], Y[NS], dX[NS], dY[NS], L = 0.0;
    int k;
    snake_model_positions(p, x, X, Y);
    snake_model_velocities(p, x, dX, dY);
    for (k = 0; k < p->n; k++) {
        L += p->m * (X[k] * dY[k] - Y[k] * dX[k]) + p->J * x[p->n + 2 + k];
    }
    return L;
}

/* No friction, no torque: linear momentum, angular momentum and kinetic
 * energy are conserved, with both integrators over a long run. */
static void test_conservation_without_friction(void)
{
    const int n = 10;
    double x[NS], u[NS] = {0}, P0[2], P1[2];
    int method, i, k;
    for (method = 0; method < 2; method++) {
        snake_model_params_t p = params(n, SNAKE_FRICTION_VISCOUS);
        double E0, L0;
        p.c_t = 0.0;
        p.c_n = 0.0;
        rng_state = 12345u;
        random_state(n, x, u);
        for (k = 0; k < n - 1; k++) {
            u[k] = 0.0;
        }
        snake_model_momentum(&p, x, P0);
        E0 = snake_model_kinetic_energy(&p, x);
        L0 = angular_momentum(&p, x);
        for (i = 0; i < 20000; i++) { /* 20 s at 1 ms */
            TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                                  snake_integrate_step(method, &p, i * 1e-3, x, u, 1e-3, x));
        }
        snake_model_momentum(&p, x, P1);
        TEST_ASSERT_DOUBLE_WITHIN(1e-12, P0[0], P1[0]);
        TEST_ASSERT_DOUBLE_WITHIN(1e-12, P0[1], P1[1]);
        TEST_ASSERT_DOUBLE_WITHIN(1e-4 * fabs(L0) + 1e-9, L0, angular_momentum(&p, x));
        TEST_ASSERT_DOUBLE_WITHIN(1e-3 * E0, E0, snake_model_kinetic_energy(&p, x));
        /* the links did move a lot */
        TEST_ASSERT_TRUE(fabs(x[2 * n + 2] - P0[0] / (n * p.m)) < 1e-12);
    }
}

/* Viscous friction and no torque: kinetic energy never increases. */
static void test_viscous_energy_never_increases(void)
{
    const int n = 10;
    double x[NS], u[NS], Eprev, E0;
    int method, i, k;
    for (method = 0; method < 2; method++) {
        snake_model_params_t p = params(n, SNAKE_FRICTION_VISCOUS);
        random_state(n, x, u);
        for (k = 0; k < n - 1; k++) {
            u[k] = 0.0;
        }
        Eprev = E0 = snake_model_kinetic_energy(&p, x);
        TEST_ASSERT_TRUE(E0 > 0.1);
        for (i = 0; i < 5000; i++) {
            double E;
            TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                                  snake_integrate_step(method, &p, i * 2e-3, x, u, 2e-3, x));
            E = snake_model_kinetic_energy(&p, x);
            TEST_ASSERT_TRUE(E <= Eprev * (1.0 + 1e-12));
            Eprev = E;
        }
        TEST_ASSERT_TRUE(Eprev < 0.5 * E0); /* and it did decay */
    }
}

/* Substeps are exactly repeated steps with u held. */
static void test_substeps_equal_repeated_steps(void)
{
    const int n = 6;
    snake_model_params_t p = params(n, SNAKE_FRICTION_COULOMB);
    double x[NS], u[NS], a[NS], b[NS];
    int i;
    random_state(n, x, u);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                          snake_integrate_substeps(SNAKE_INT_ODE3, &p, 0.0, x, u, 0.01, 1, a));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_integrate_step(SNAKE_INT_ODE3, &p, 0.0, x, u, 0.01, b));
    TEST_ASSERT_EQUAL_MEMORY(a, b, sizeof(double) * SNAKE_SIM_STATE_LEN(n));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                          snake_integrate_substeps(SNAKE_INT_RK4, &p, 0.0, x, u, 0.01, 4, a));
    memcpy(b, x, sizeof b);
    for (i = 0; i < 4; i++) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                              snake_integrate_step(SNAKE_INT_RK4, &p, i * 0.0025, b, u, 0.0025, b));
    }
    for (i = 0; i < SNAKE_SIM_STATE_LEN(n); i++) {
        TEST_ASSERT_DOUBLE_WITHIN(1e-14 * (1.0 + fabs(b[i])), b[i], a[i]);
    }
}

/* Global error over 1 s on a smooth problem (viscous friction, constant
 * torque): halving the step divides it by ~8 for ode3 and ~16 for RK4. */
static double global_error(int method, int steps, const double *xref, const double *x0,
                           const snake_model_params_t *p, const double *u)
{
    double x[NS], d[NS];
    int i;
    const int ns = SNAKE_SIM_STATE_LEN(p->n);
    memcpy(x, x0, sizeof(double) * ns);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_integrate_substeps(method, p, 0.0, x, u, 1.0, steps, x));
    for (i = 0; i < ns; i++) {
        d[i] = x[i] - xref[i];
    }
    return max_abs(d, ns);
}

static void test_integrator_order(void)
{
    const int n = 8;
    snake_model_params_t p = params(n, SNAKE_FRICTION_VISCOUS);
    double x0[NS], u[NS], xref[NS];
    double e[4], r;
    int method, i;
    rng_state = 999u;
    random_state(n, x0, u);
    for (i = 0; i < n - 1; i++) {
        u[i] *= 0.02; /* gentle: the links should not spin up */
    }
    memcpy(xref, x0, sizeof xref);
    TEST_ASSERT_EQUAL_INT(
        SNAKE_OK, snake_integrate_substeps(SNAKE_INT_RK4, &p, 0.0, xref, u, 1.0, 20000, xref));
    for (method = 0; method < 2; method++) {
        for (i = 0; i < 4; i++) {
            e[i] = global_error(method, 50 << i, xref, x0, &p, u);
        }
        printf("order test, %s: errors %.3e %.3e %.3e %.3e, ratios %.2f %.2f %.2f\n",
               method == SNAKE_INT_ODE3 ? "ode3" : "rk4", e[0], e[1], e[2], e[3], e[0] / e[1],
               e[1] / e[2], e[2] / e[3]);
        for (i = 0; i < 3; i++) {
            r = e[i] / e[i + 1];
            if (method == SNAKE_INT_ODE3) {
                TEST_ASSERT_TRUE_MESSAGE(r > 6.0 && r < 10.0, "ode3 error ratio not ~8");
            } else {
                TEST_ASSERT_TRUE_MESSAGE(r > 12.0 && r < 20.0, "RK4 error ratio not ~16");
            }
        }
    }
}

/* The stand-in controller moves the robot forward (towards its head, +x). */
static void test_serpenoid_moves_forward(void)
{
    const int n = 10;
    snake_model_params_t p = params(n, SNAKE_FRICTION_COULOMB);
    snake_demo_ctrl_t c;
    double x[NS] = {0};
    snake_demo_ctrl_default(&c);
    TEST_ASSERT_EQUAL_INT(
        SNAKE_OK, snake_demo_run(&c, &p, SNAKE_INT_ODE3, 0.01, SNAKE_SIM_DEFAULT_SUBSTEPS, 500, x));
    TEST_ASSERT_TRUE(x[n] > 0.1);
    TEST_ASSERT_TRUE(fabs(x[n + 1]) < x[n]);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_defaults_are_the_documented_robot);
    RUN_TEST(test_invalid_params_are_rejected);
    RUN_TEST(test_integrator_rejects_bad_arguments);
    RUN_TEST(test_fast_matches_dense);
    RUN_TEST(test_rest_and_simple_torque);
    RUN_TEST(test_kinematics);
    RUN_TEST(test_power_balance);
    RUN_TEST(test_conservation_without_friction);
    RUN_TEST(test_viscous_energy_never_increases);
    RUN_TEST(test_substeps_equal_repeated_steps);
    RUN_TEST(test_integrator_order);
    RUN_TEST(test_serpenoid_moves_forward);
    return UNITY_END();
}
