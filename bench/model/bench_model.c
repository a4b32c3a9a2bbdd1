/* SPDX-License-Identifier: MIT
 * bench_model.c - speed of the C snake model (built -O2, no sanitizers).
 *
 * Load: the closed loop of model (1) (Coulomb, default parameters) with the
 * stand-in serpenoid + PD joint controller of model_demo.h, from the straight
 * pose, ode3. For each N it prints one line
 *   RESULT kind=<loop|rhs> n=<N> solver=<fast|dense> method=ode3 h=<s> substeps=<k>
 *          steps=<count> cpu_s=<s> wall_s=<s> us_per_step=<us> ns_per_step_link=<ns>
 *          rt=<x> rt_wall=<x>
 * where a "step" is one control period (k physics steps) for kind=loop, and
 * one right-hand-side evaluation for kind=rhs; times are the best of three
 * repetitions in process CPU time (us_per_step, rt = simulated / CPU time);
 * rt_wall uses the wall clock of the same repetition.
 * bench/model/bench_model.py runs this and the numpy twin and prints the table.
 *
 * Usage: bench_model [target_cpu_seconds_per_case]   (default 0.4)
 */
#define _POSIX_C_SOURCE 199309L

#include "integrator.h"
#include "model.h"
#include "model_demo.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

/* CPU time of this process: the machine may be shared, and CPU time is what
 * a loaded machine does not distort (the wall clock is printed as well). */
static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static volatile double sink;

/* Closed-loop periods, best of 3 repetitions. */
static int time_loop(int n, int solver, int substeps, double target, double *best_wall,
                     double *wall_of_best, long *periods)
{
    snake_model_params_t p;
    snake_demo_ctrl_t c;
    double x[SNAKE_SIM_MAX_STATE];
    long np = 50;
    int rep, st;
    snake_model_params_default(&p, n);
    p.solver = solver;
    snake_demo_ctrl_default(&c);
    /* calibrate */
    for (;;) {
        double t0, t1;
        memset(x, 0, sizeof x);
        t0 = now();
        st = snake_demo_run(&c, &p, SNAKE_INT_ODE3, 0.01, substeps, np, x);
        t1 = now();
        if (st != SNAKE_OK) {
            return st;
        }
        if (t1 - t0 > 0.05 * target || np > 100000000L) {
            np = (long)((double)np * target / (t1 - t0)) + 1;
            break;
        }
        np *= 4;
    }
    *best_wall = 1e30;
    for (rep = 0; rep < 3; rep++) {
        double t0, t1, w0, w1;
        memset(x, 0, sizeof x);
        w0 = wall_now();
        t0 = now();
        st = snake_demo_run(&c, &p, SNAKE_INT_ODE3, 0.01, substeps, np, x);
        t1 = now();
        w1 = wall_now();
        if (st != SNAKE_OK) {
            return st;
        }
        sink = x[n];
        if (t1 - t0 < *best_wall) {
            *best_wall = t1 - t0;
            *wall_of_best = w1 - w0;
        }
    }
    *periods = np;
    return SNAKE_OK;
}

/* Right-hand side alone on a fixed curved state. */
static int time_rhs(int n, int solver, double target, double *best_wall, double *wall_of_best,
                    long *evals)
{
    snake_model_params_t p;
    double x[SNAKE_SIM_MAX_STATE] = {0}, u[SNAKE_SIM_MAX_LINKS] = {0}, dx[SNAKE_SIM_MAX_STATE];
    long ne = 100, i;
    int k, rep, st;
    snake_model_params_default(&p, n);
    p.solver = solver;
    for (k = 0; k < n; k++) {
        x[k] = 0.5 * ((k % 3) - 1);
        x[n + 2 + k] = 0.3 * ((k % 5) - 2);
    }
    for (k = 0; k < n - 1; k++) {
        u[k] = 0.1 * ((k % 4) - 1.5);
    }
    for (;;) {
        double t0 = now(), t1;
        for (i = 0; i < ne; i++) {
            st = snake_model_rhs(&p, 0.0, x, u, dx);
            if (st != SNAKE_OK) {
                return st;
            }
            sink = dx[n + 2];
        }
        t1 = now();
        if (t1 - t0 > 0.05 * target || ne > 100000000L) {
            ne = (long)((double)ne * target / (t1 - t0)) + 1;
            break;
        }
        ne *= 4;
    }
    *best_wall = 1e30;
    for (rep = 0; rep < 3; rep++) {
        double w0 = wall_now(), t0 = now(), t1, w1;
        for (i = 0; i < ne; i++) {
            st = snake_model_rhs(&p, 0.0, x, u, dx);
            if (st != SNAKE_OK) {
                return st;
            }
            sink = dx[n + 2];
        }
        t1 = now();
        w1 = wall_now();
        if (t1 - t0 < *best_wall) {
            *best_wall = t1 - t0;
            *wall_of_best = w1 - w0;
        }
    }
    *evals = ne;
    return SNAKE_OK;
}

static void print_line(const char *kind, int n, int solver, int substeps, long count, double cpu,
                       double wall, double sim_per_count)
{
    const double us = 1e6 * cpu / (double)count;
    const double sim = sim_per_count * (double)count;
    printf("RESULT kind=%s n=%d solver=%s method=ode3 h=%g substeps=%d steps=%ld cpu_s=%.4f "
           "wall_s=%.4f us_per_step=%.4f ns_per_step_link=%.2f rt=%.1f rt_wall=%.1f\n",
           kind, n, solver == SNAKE_SOLVER_FAST ? "fast" : "dense", 0.01 / substeps, substeps,
           count, cpu, wall, us, 1e3 * us / n, sim / cpu, sim / wall);
}

int main(int argc, char **argv)
{
    static const int ns[] = {10, 20, 50, 100};
    const double target = argc > 1 ? atof(argv[1]) : 0.4;
    int i, st;
    for (i = 0; i < 4; i++) {
        double cpu, wall;
        long cnt;
        st = time_loop(ns[i], SNAKE_SOLVER_FAST, 1, target, &cpu, &wall, &cnt);
        if (st != SNAKE_OK) {
            fprintf(stderr, "bench_model: N=%d loop: %s\n", ns[i], snake_model_strerror(st));
            return 1;
        }
        print_line("loop", ns[i], SNAKE_SOLVER_FAST, 1, cnt, cpu, wall, 0.01);
        st = time_loop(ns[i], SNAKE_SOLVER_FAST, SNAKE_SIM_DEFAULT_SUBSTEPS, target, &cpu, &wall,
                       &cnt);
        if (st != SNAKE_OK) {
            fprintf(stderr, "bench_model: N=%d loop/substeps: %s\n", ns[i],
                    snake_model_strerror(st));
            return 1;
        }
        print_line("loop", ns[i], SNAKE_SOLVER_FAST, SNAKE_SIM_DEFAULT_SUBSTEPS, cnt, cpu, wall,
                   0.01);
        st = time_rhs(ns[i], SNAKE_SOLVER_FAST, 0.5 * target, &cpu, &wall, &cnt);
        if (st != SNAKE_OK) {
            fprintf(stderr, "bench_model: N=%d rhs: %s\n", ns[i], snake_model_strerror(st));
            return 1;
        }
        print_line("rhs", ns[i], SNAKE_SOLVER_FAST, 1, cnt, cpu, wall, 0.0);
        st = time_rhs(ns[i], SNAKE_SOLVER_DENSE, 0.25 * target, &cpu, &wall, &cnt);
        if (st != SNAKE_OK) {
            fprintf(stderr, "bench_model: N=%d dense rhs: %s\n", ns[i], snake_model_strerror(st));
            return 1;
        }
        print_line("rhs", ns[i], SNAKE_SOLVER_DENSE, 1, cnt, cpu, wall, 0.0);
        fflush(stdout);
    }
    return 0;
}
