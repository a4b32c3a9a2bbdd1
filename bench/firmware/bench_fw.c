/* SPDX-License-Identifier: MIT
 * bench_fw.c - cost of one controller tick on the host (make bench).
 *
 *   bench_fw time        median ns per tick (and per joint) for N = 10, 20, 50,
 *                        against the serpenoid reference generator
 *                        (snake_serpenoid_refs: N-1 sinf and the clamp)
 *                        measured in the same run
 *   bench_fw count N T   run T ticks at N links, for callgrind's instruction count
 *   bench_fw size        bytes of the controller state (this build's SNAKE_MAX_LINKS)
 *
 * One "tick" is snake_mg_step: advance the head, grow/trim the curve, align
 * the virtual snake and clamp the references.
 */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "snake/gait.h"
#include "snake/motion.h"

#define BATCH   100
#define BATCHES 200
#define WARMUP  3000 /* ticks: the virtual snake is wholly on the curve after ~15 s */

static snake_mg_t mg;
static volatile float sink;

static double now_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec * 1e9 + (double)ts.tv_nsec;
}

static int cmp(const void *a, const void *b)
{
    const double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static void setup(int n)
{
    snake_mg_config_t cfg;
    snake_gait_t g;
    float phi[SNAKE_MAX_JOINTS];
    int k;
    if (snake_mg_config_default(&cfg, (uint16_t)n, 0.2f) != SNAKE_OK ||
        snake_gait_lateral_undulation(&g, 0.2f) != SNAKE_OK ||
        snake_mg_init(&mg, &cfg, &g) != SNAKE_OK) {
        fprintf(stderr, "bench_fw: setup failed for N = %d\n", n);
        exit(1);
    }
    /* a long body needs the curve to have grown under it first */
    for (k = 0; k < WARMUP * (n / 10 + 1); ++k)
        (void)snake_mg_step(&mg, 0.01f, 0.0f, 0.0f, phi, (uint16_t)(n - 1));
}

static double median_tick_ns(int n, int serpenoid)
{
    static double batch_ns[BATCHES];
    float phi[SNAKE_MAX_JOINTS];
    snake_serpenoid_t sp;
    int b, k;
    float t = 0.0f;
    /* the "common approach": 30 deg, 70 deg/s, 40 deg, limit 90 deg */
    if (snake_serpenoid_init(&sp, 0.5236f, 1.2217f, 0.6981f, 0.0f, 1.5708f) != SNAKE_OK) {
        fprintf(stderr, "bench_fw: serpenoid init failed\n");
        exit(1);
    }
    for (b = 0; b < BATCHES; ++b) {
        const double t0 = now_ns();
        for (k = 0; k < BATCH; ++k) {
            if (serpenoid) {
                if (snake_serpenoid_refs(&sp, t, (uint16_t)(n - 1), phi) != SNAKE_OK) {
                    fprintf(stderr, "bench_fw: serpenoid failed\n");
                    exit(1);
                }
                t += 0.01f;
            } else if (snake_mg_step(&mg, 0.01f, 0.0f, 0.0f, phi, (uint16_t)(n - 1)) != SNAKE_OK) {
                fprintf(stderr, "bench_fw: step failed\n");
                exit(1);
            }
            sink = phi[0];
        }
        batch_ns[b] = (now_ns() - t0) / BATCH;
    }
    qsort(batch_ns, BATCHES, sizeof batch_ns[0], cmp);
    return batch_ns[BATCHES / 2];
}

/* The measured ticks, in a function of their own so callgrind can count
 * just these (--toggle-collect=bench_ticks), not the warm-up. */
__attribute__((noinline)) static void bench_ticks(int n, long ticks)
{
    float phi[SNAKE_MAX_JOINTS];
    long k;
    for (k = 0; k < ticks; ++k) (void)snake_mg_step(&mg, 0.01f, 0.0f, 0.0f, phi, (uint16_t)(n - 1));
    sink = phi[0];
}

int main(int argc, char **argv)
{
    if (argc >= 2 && strcmp(argv[1], "time") == 0) {
        static const int ns[3] = {10, 20, 50};
        int i;
        printf("controller tick on the host (median of %d batches of %d ticks)\n", BATCHES, BATCH);
        printf("%4s %12s %14s %16s %12s\n", "N", "ns/tick", "ns/joint", "serpenoid ns", "ratio");
        for (i = 0; i < 3; ++i) {
            double mgt, base;
            setup(ns[i]);
            mgt = median_tick_ns(ns[i], 0);
            base = median_tick_ns(ns[i], 1);
            printf("%4d %12.0f %14.1f %16.0f %11.1fx\n", ns[i], mgt, mgt / (ns[i] - 1), base,
                   mgt / base);
        }
        printf("goal: <= 1000 ns per joint per tick (stretch 300)\n");
        return 0;
    }
    if (argc >= 4 && strcmp(argv[1], "count") == 0) {
        const int n = atoi(argv[2]);
        const long ticks = atol(argv[3]);
        if (n < 2 || n > SNAKE_MAX_LINKS || ticks < 1) {
            fprintf(stderr, "bench_fw: count: N in 2..%d and TICKS >= 1\n", SNAKE_MAX_LINKS);
            return 2;
        }
        setup(n);
        bench_ticks(n, ticks);
        return 0;
    }
    if (argc >= 2 && strcmp(argv[1], "size") == 0) {
        printf("SNAKE_MAX_LINKS=%d SNAKE_CURVE_CAPACITY=%d: sizeof(snake_mg_t) = %zu bytes "
               "(of which the SCP ring buffer and its segments %zu)\n",
               SNAKE_MAX_LINKS, SNAKE_CURVE_CAPACITY, sizeof(snake_mg_t), sizeof(snake_curve_t));
        return 0;
    }
    fprintf(stderr, "usage: bench_fw time | count N TICKS | size\n");
    return 2;
}
