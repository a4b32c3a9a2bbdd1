/* SPDX-License-Identifier: MIT
 * bench_contact.c - cost of the obstacle contacts (world.h): one control
 * period (10 ode3 physics steps of 1 ms, snake_integrate_substeps_world) from
 * a fixed wavy state, on flat ground (no world) and in worlds of 0, 100 and
 * 10^4 pegs, at N = 10 and 50. The pegs are a square lattice of 0.3 m pitch
 * (radius 0.05 m) centred on the robot, so the 100- and 10^4-peg fields look
 * the same near the body: a few links touch, and what the larger field adds
 * is the broad phase's work only. Cases are interleaved and each is the best
 * of 5 repetitions in process CPU time, so the ratios against flat come from
 * the same run on the same (shared) machine. One line per case:
 *   RESULT kind=contact n=<N> pegs=<flat|0|100|10000> us_per_period=<us>
 *          ratio_flat=<x> touching=<links in contact>
 * The contact stiffness is 2e4 N/m here (the start state overlaps a few
 * pegs; the cost of a step does not depend on k).
 * Usage: bench_contact [target_cpu_seconds_per_case]   (default 0.2)
 */
#define _POSIX_C_SOURCE 199309L

#include "integrator.h"
#include "model.h"
#include "world.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <math.h>

#define MAX_PEGS  10000
#define PITCH     0.3
#define MAX_CELLS 200000

static snake_peg_t pegs[MAX_PEGS];
static int cells[MAX_CELLS], items[MAX_PEGS];
static volatile double sink;

static double now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* A wavy body around the origin, moving; u a steady bend. */
static void start_state(int n, double *x, double *u)
{
    int k;
    memset(x, 0, sizeof(double) * (size_t)SNAKE_SIM_STATE_LEN(n));
    for (k = 0; k < n; k++) {
        x[k] = 0.5 * sin(0.8 * k);
        x[n + 2 + k] = 0.3 * cos(0.8 * k);
    }
    x[n] = 0.25; /* between lattice rows */
    x[n + 1] = 0.2;
    x[2 * n + 2] = 0.1;
    for (k = 0; k < n - 1; k++) u[k] = 0.5 * sin(0.8 * k + 1.0);
}

static int lattice(int side, double pitch)
{
    int i, j, m = 0;
    for (i = 0; i < side; i++) {
        for (j = 0; j < side; j++) {
            pegs[m].x = (i - side / 2) * pitch;
            pegs[m].y = (j - side / 2) * pitch;
            pegs[m].r = 0.05;
            m++;
        }
    }
    return m;
}

/* CPU seconds for `reps` periods from the start state. */
static double time_case(const snake_model_params_t *p, const snake_world_t *w, long reps)
{
    double x0[SNAKE_SIM_MAX_STATE], x[SNAKE_SIM_MAX_STATE], u[SNAKE_SIM_MAX_LINKS];
    double t0;
    long i;
    start_state(p->n, x0, u);
    t0 = now();
    for (i = 0; i < reps; i++) {
        memcpy(x, x0, sizeof x);
        if (snake_integrate_substeps_world(SNAKE_INT_ODE3, p, w, 0.0, x, u, 0.01, 10, x) !=
            SNAKE_OK) {
            fprintf(stderr, "bench_contact: integration failed\n");
            exit(1);
        }
        sink = x[p->n];
    }
    return now() - t0;
}

static int touching(const snake_model_params_t *p, const snake_world_t *w)
{
    double x[SNAKE_SIM_MAX_STATE], u[SNAKE_SIM_MAX_LINKS];
    snake_link_contact_t lc[SNAKE_SIM_MAX_LINKS];
    int k, t = 0;
    start_state(p->n, x, u);
    if (w == NULL || snake_model_contacts(p, w, x, lc, NULL, NULL) != SNAKE_OK) return 0;
    for (k = 0; k < p->n; k++) t += lc[k].n > 0;
    return t;
}

int main(int argc, char **argv)
{
    static const int ns[2] = {10, 50};
    static const char *names[4] = {"flat", "0", "100", "10000"};
    const double target = argc > 1 ? atof(argv[1]) : 0.2;
    snake_contact_params_t cp;
    snake_world_t w[4];
    int in, c, rep, npeg[4] = {0, 0, 0, 0};
    (void)snake_contact_params_default(&cp);
    /* The fixed start state overlaps a few pegs by millimetres; a softer law
     * keeps that start tame at N = 50 (the cost does not depend on k). */
    cp.k = 2.0e4;
    for (in = 0; in < 2; in++) {
        snake_model_params_t p;
        double best[4] = {1e30, 1e30, 1e30, 1e30};
        long reps;
        snake_model_params_default(&p, ns[in]);
        /* worlds (the grids are rebuilt per N: the arrays are shared) */
        for (c = 1; c < 4; c++) {
            int m = c == 1 ? 0 : lattice(c == 2 ? 10 : 100, PITCH);
            npeg[c] = m;
            (void)m;
        }
        reps = (long)(target / fmax(time_case(&p, NULL, 20) / 20.0, 1e-9)) + 1;
        for (rep = 0; rep < 5; rep++) {
            for (c = 0; c < 4; c++) {
                double t;
                const snake_world_t *wp = NULL;
                if (c > 0) {
                    int m = c == 1 ? 0 : lattice(c == 2 ? 10 : 100, PITCH);
                    if (snake_world_init(&w[c], &cp, pegs, m, NULL, 0, 0.26, cells, MAX_CELLS,
                                         items) != SNAKE_OK) {
                        fprintf(stderr, "bench_contact: world refused\n");
                        return 1;
                    }
                    wp = &w[c];
                }
                t = time_case(&p, wp, reps) / (double)reps;
                if (t < best[c]) best[c] = t;
            }
        }
        for (c = 0; c < 4; c++) {
            int m = c == 0 ? 0 : (c == 1 ? 0 : lattice(c == 2 ? 10 : 100, PITCH));
            int tch = 0;
            if (c > 0) {
                (void)snake_world_init(&w[c], &cp, pegs, m, NULL, 0, 0.26, cells, MAX_CELLS, items);
                tch = touching(&p, &w[c]);
            }
            printf(
                "RESULT kind=contact n=%d pegs=%s us_per_period=%.2f ratio_flat=%.3f touching=%d\n",
                ns[in], names[c], 1e6 * best[c], best[c] / best[0], tch);
        }
    }
    (void)npeg;
    return 0;
}
