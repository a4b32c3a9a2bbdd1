/* SPDX-License-Identifier: MIT
 * model_study.c - the numerical studies behind the model's defaults
 * (`make model-study`; figures quoted in README.md):
 *
 *   steps  distance travelled in 10 s vs physics step h and Coulomb eps,
 *          ode3 and RK4 (N = 10, mu_t = 0.1, mu_n = 1, serpenoid + PD,
 *          control period 10 ms with the torque held, 0.01/h substeps)
 *   eps    effect of the sgn regularisation at a converged step
 *   gains  which joint PD gains are stable / track well with the 10 ms
 *          zero-order-hold controller
 *
 * Usage: model_study [steps|eps|gains]...   (no argument: all three)
 */
#include "integrator.h"
#include "model.h"
#include "model_demo.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define NL      10
#define T_END   10.0
#define DT_CTRL 0.01
#define RAD2DEG (180.0 / 3.14159265358979323846)

typedef struct {
    int status;
    double dist;    /* |p(T) - p(0)| (m) */
    double dx;      /* p_x(T) (m) */
    double heading; /* theta_bar(T) (deg) */
    double track;   /* RMS joint tracking error over the last half (deg) */
    double umax;    /* largest |u| seen (N m) */
} result_t;

static result_t run_n(int n, double mu_t, double mu_n, double eps, int method, int substeps,
                      double kp, double kd)
{
    snake_model_params_t p;
    snake_demo_ctrl_t c;
    double x[SNAKE_SIM_MAX_STATE] = {0}, u[SNAKE_SIM_MAX_LINKS];
    const long periods = (long)(T_END / DT_CTRL + 0.5);
    double se = 0.0;
    long i, cnt = 0;
    result_t r;
    memset(&r, 0, sizeof r);
    snake_model_params_default(&p, n);
    p.coulomb_eps = eps;
    p.mu_t = mu_t;
    p.mu_n = mu_n;
    snake_demo_ctrl_default(&c);
    c.kp = kp;
    c.kd = kd;
    for (i = 0; i < periods; i++) {
        const double t = (double)i * DT_CTRL;
        int j;
        snake_demo_torques(&c, &p, t, x, u);
        for (j = 0; j < n - 1; j++) {
            if (fabs(u[j]) > r.umax) {
                r.umax = fabs(u[j]);
            }
        }
        if (t >= 0.5 * T_END) {
            double ref[SNAKE_SIM_MAX_LINKS];
            (void)snake_demo_refs(&c, n - 1, t, ref);
            for (j = 0; j < n - 1; j++) {
                const double e = ref[j] - (x[j] - x[j + 1]);
                se += e * e;
                cnt++;
            }
        }
        r.status = snake_integrate_substeps(method, &p, t, x, u, DT_CTRL, substeps, x);
        if (r.status != SNAKE_OK) {
            return r;
        }
    }
    r.dist = sqrt(x[n] * x[n] + x[n + 1] * x[n + 1]);
    r.dx = x[n];
    r.heading = snake_model_heading(&p, x) * RAD2DEG;
    r.track = sqrt(se / (double)cnt) * RAD2DEG;
    return r;
}

static result_t run(double eps, int method, int substeps, double kp, double kd)
{
    return run_n(NL, 0.1, 1.0, eps, method, substeps, kp, kd);
}

static const int substeps_list[] = {1, 2, 5, 10, 20, 50, 100, 200, 400};
#define NSUB ((int)(sizeof substeps_list / sizeof substeps_list[0]))

static void study_steps(void)
{
    static const double eps_list[] = {0.0, 1e-4, 1e-3, 1e-2, 1e-1};
    const int neps = (int)(sizeof eps_list / sizeof eps_list[0]);
    int m, e, s;
    printf("\n== Step study: N=%d, 10 s, mu_t=0.1 mu_n=1, serpenoid 30 deg / 70 deg/s / 40 deg,\n"
           "   kp=%.3g kd=%.3g, torque held over each 10 ms control period, h = 0.01/k.\n"
           "   Distance |p(10 s)| in m (rel. change vs the finest h in brackets).\n",
           NL, SNAKE_SIM_DEFAULT_KP, SNAKE_SIM_DEFAULT_KD);
    for (m = 0; m < 2; m++) {
        printf("\n%s\n%-10s", m == 0 ? "ode3" : "RK4", "h (s)");
        for (e = 0; e < neps; e++) {
            char lab[32];
            if (eps_list[e] == 0.0) {
                snprintf(lab, sizeof lab, "eps=0(sgn)");
            } else {
                snprintf(lab, sizeof lab, "eps=%g", eps_list[e]);
            }
            printf(" %19s", lab);
        }
        printf("\n");
        {
            result_t res[NSUB][8];
            for (s = 0; s < NSUB; s++) {
                for (e = 0; e < neps; e++) {
                    res[s][e] = run(eps_list[e], m, substeps_list[s], SNAKE_SIM_DEFAULT_KP,
                                    SNAKE_SIM_DEFAULT_KD);
                }
            }
            for (s = 0; s < NSUB; s++) {
                printf("%-10g", DT_CTRL / substeps_list[s]);
                for (e = 0; e < neps; e++) {
                    const result_t *r = &res[s][e];
                    const result_t *ref = &res[NSUB - 1][e];
                    if (r->status != SNAKE_OK) {
                        printf(" %19s", "diverged");
                    } else {
                        printf("   %6.4f (%+7.2f%%)", r->dist,
                               100.0 * (r->dist - ref->dist) / ref->dist);
                    }
                }
                printf("\n");
            }
        }
    }
}

static void study_steps_detail(void)
{
    int s;
    printf("\n== Default eps = %g, ode3: distance, final heading, tracking error vs h\n",
           SNAKE_SIM_DEFAULT_COULOMB_EPS);
    printf("%-10s %10s %12s %14s\n", "h (s)", "dist (m)", "heading(deg)", "track RMS(deg)");
    for (s = 0; s < NSUB; s++) {
        const result_t r = run(SNAKE_SIM_DEFAULT_COULOMB_EPS, SNAKE_INT_ODE3, substeps_list[s],
                               SNAKE_SIM_DEFAULT_KP, SNAKE_SIM_DEFAULT_KD);
        if (r.status != SNAKE_OK) {
            printf("%-10g %10s\n", DT_CTRL / substeps_list[s], "diverged");
        } else {
            printf("%-10g %10.4f %12.3f %14.3f\n", DT_CTRL / substeps_list[s], r.dist, r.heading,
                   r.track);
        }
    }
}

static void study_eps(void)
{
    static const double eps_list[] = {1e-1, 3e-2, 1e-2, 3e-3, 1e-3, 3e-4, 1e-4, 0.0};
    const int neps = (int)(sizeof eps_list / sizeof eps_list[0]);
    int e;
    printf("\n== Effect of the sgn regularisation eps (ode3, h = 2.5e-5 s, i.e. 400 substeps;\n"
           "   same run as above). eps=0 is the exact sgn.\n");
    printf("%-10s %10s %10s %12s %14s\n", "eps (m/s)", "dist (m)", "p_x (m)", "heading(deg)",
           "track RMS(deg)");
    for (e = 0; e < neps; e++) {
        const result_t r =
            run(eps_list[e], SNAKE_INT_ODE3, 400, SNAKE_SIM_DEFAULT_KP, SNAKE_SIM_DEFAULT_KD);
        if (r.status != SNAKE_OK) {
            printf("%-10g %10s\n", eps_list[e], "diverged");
        } else {
            printf("%-10g %10.4f %10.4f %12.3f %14.3f\n", eps_list[e], r.dist, r.dx, r.heading,
                   r.track);
        }
    }
}

static void study_gains(void)
{
    static const double kp_list[] = {5.0, 10.0, 20.0, 40.0};
    static const double kd_list[] = {0.05, 0.1, 0.15, 0.2, 0.3, 1.0};
    static const int sub_list[] = {1, 10, 10};
    static const int n_list[] = {NL, NL, 20};
    static const double mut_list[] = {0.1, 0.1, 0.1}, mun_list[] = {1.0, 1.0, 0.1};
    const int nkp = 4, nkd = 6;
    int a, b, s;
    printf("\n== Joint gains, eps = %g, 10 ms zero-order-hold controller.\n"
           "   Cell: distance (m) / RMS tracking error over the last 5 s (deg) / max |u| (N m),\n"
           "   or 'diverged' (NaN or tracking error > 90 deg).\n",
           SNAKE_SIM_DEFAULT_COULOMB_EPS);
    for (s = 0; s < 3; s++) {
        printf("\nN = %d, mu_t = %g, mu_n = %g, physics h = %g s (ode3, %d substep%s)\n%-8s",
               n_list[s], mut_list[s], mun_list[s], DT_CTRL / sub_list[s], sub_list[s],
               sub_list[s] > 1 ? "s" : "", "kp\\kd");
        for (b = 0; b < nkd; b++) {
            printf(" %21g", kd_list[b]);
        }
        printf("\n");
        for (a = 0; a < nkp; a++) {
            printf("%-8g", kp_list[a]);
            for (b = 0; b < nkd; b++) {
                const result_t r =
                    run_n(n_list[s], mut_list[s], mun_list[s], SNAKE_SIM_DEFAULT_COULOMB_EPS,
                          SNAKE_INT_ODE3, sub_list[s], kp_list[a], kd_list[b]);
                if (r.status != SNAKE_OK || r.track > 90.0) {
                    printf(" %21s", "diverged");
                } else {
                    printf("   %5.3f/%5.2f/%7.2f", r.dist, r.track, r.umax);
                }
            }
            printf("\n");
        }
    }
}

int main(int argc, char **argv)
{
    int i, any = 0;
    for (i = 1; i < argc; i++) {
        if (strcmp(argv[i], "steps") == 0) {
            study_steps();
            study_steps_detail();
            any = 1;
        } else if (strcmp(argv[i], "eps") == 0) {
            study_eps();
            any = 1;
        } else if (strcmp(argv[i], "gains") == 0) {
            study_gains();
            any = 1;
        } else {
            fprintf(stderr, "usage: %s [steps|eps|gains]...\n", argv[0]);
            return 2;
        }
    }
    if (!any) {
        study_steps();
        study_steps_detail();
        study_eps();
        study_gains();
    }
    return 0;
}
