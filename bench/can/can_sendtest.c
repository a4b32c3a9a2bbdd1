/* SPDX-License-Identifier: MIT
 * can_sendtest.c - a stand-alone sender of the joint-reference protocol,
 * for the vcan tests and the bench (the simulator's --can uses the same
 * host_sim/snakesim/sim_can.c). It publishes the firmware's serpenoid
 * references (snake/gait.h)
 *     phi_i(t) = A sin(omega t + (i - 1) delta),  i = 1..n,
 * omega = pi rad/s (0.5 Hz), delta = 0.6 rad, one tick per control period, and can write them to a
 * CSV in the simulator's format (header "t,phi_ref_1,...,phi_ref_n", one row per tick).
 *
 *   can_sendtest --iface vcan0 [--joints 9] [--ticks 500] [--rate 100]
 *                [--base-id 0x100] [--amp 0.5] [--csv FILE] [--nan-at TICK]
 *                [--duration S]
 *
 * --rate 0 sends as fast as it can (bench); --duration stops after S seconds
 * of wall-clock time even if --ticks is not reached; SIGINT or SIGTERM stop
 * it after the current tick (the CSV then holds exactly the ticks sent). The last line on stdout
 * is a key=value summary: ticks, sent, dropped, rejected, errors, last_errno
 * (ENOBUFS, EAGAIN, 0 or other), seconds, fps.
 */
#include "sim_can.h"
#include "snake/gait.h"

#include <errno.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#define SERP_OMEGA 3.14159265358979 /* rad/s: 0.5 Hz */
#define SERP_DELTA 0.6              /* rad between neighbouring joints */
#define SERP_LIMIT 3.14159265       /* rad: no clamping at --amp <= 3 */

static volatile sig_atomic_t stop_requested = 0;

static void on_signal(int sig)
{
    (void)sig;
    stop_requested = 1;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + (double)ts.tv_nsec * 1e-9;
}

static void usage(void)
{
    fprintf(stderr, "usage: can_sendtest --iface IFACE [--joints N] [--ticks T] [--rate HZ] "
                    "[--base-id ID] [--amp RAD] [--csv FILE] [--nan-at TICK] [--duration S]\n");
}

static int parse_long(const char *s, long lo, long hi, long *out)
{
    char *end;
    long v;
    errno = 0;
    v = strtol(s, &end, 0);
    if (errno != 0 || end == s || *end != '\0' || v < lo || v > hi) {
        return -1;
    }
    *out = v;
    return 0;
}

typedef struct {
    const char *iface, *csv_path;
    long joints, ticks, base, nan_at;
    double rate, amp, duration;
} sendtest_opts_t;

/* -1: go on; else the exit status (0 after --help, 2 for a bad argument). */
static int parse_args(sendtest_opts_t *o, int argc, char **argv)
{
    int i;
    for (i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const char *v = (i + 1 < argc) ? argv[i + 1] : NULL;
        int bad = 0;
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            usage();
            return 0;
        }
        if (v == NULL) {
            fprintf(stderr, "can_sendtest: %s needs a value\n", a);
            return 2;
        }
        if (strcmp(a, "--iface") == 0) {
            o->iface = v;
        } else if (strcmp(a, "--csv") == 0) {
            o->csv_path = v;
        } else if (strcmp(a, "--joints") == 0) {
            bad = parse_long(v, 1, SNAKE_CAN_MAX_JOINTS, &o->joints);
        } else if (strcmp(a, "--ticks") == 0) {
            bad = parse_long(v, 0, 2000000000L, &o->ticks);
        } else if (strcmp(a, "--base-id") == 0) {
            bad = parse_long(v, 0, SNAKE_CAN_MAX_BASE_ID, &o->base);
        } else if (strcmp(a, "--nan-at") == 0) {
            bad = parse_long(v, 0, 2000000000L, &o->nan_at);
        } else if (strcmp(a, "--rate") == 0) {
            o->rate = atof(v);
            bad = !(o->rate >= 0.0 && o->rate <= 1e6);
        } else if (strcmp(a, "--amp") == 0) {
            o->amp = atof(v);
            bad = !(o->amp >= 0.0 && o->amp <= 3.0);
        } else if (strcmp(a, "--duration") == 0) {
            o->duration = atof(v);
            bad = !(o->duration >= 0.0);
        } else {
            fprintf(stderr, "can_sendtest: unknown option %s\n", a);
            usage();
            return 2;
        }
        if (bad) {
            fprintf(stderr, "can_sendtest: bad value for %s: %s\n", a, v);
            return 2;
        }
        ++i;
    }
    if (o->iface == NULL) {
        fprintf(stderr, "can_sendtest: --iface is required\n");
        return 2;
    }
    return -1;
}

/* The CSV with its header, or NULL (message printed) if it cannot be written. */
static FILE *open_csv(const char *path, long joints)
{
    FILE *csv = fopen(path, "w");
    long i;
    if (csv == NULL) {
        fprintf(stderr, "can_sendtest: %s: %s\n", path, strerror(errno));
        return NULL;
    }
    fprintf(csv, "t");
    for (i = 1; i <= joints; ++i) {
        fprintf(csv, ",phi_ref_%ld", i);
    }
    fprintf(csv, "\n");
    return csv;
}

static void wait_period(struct timespec *next, double rate)
{
    long step = (long)(1e9 / rate);
    next->tv_nsec += step % 1000000000L;
    next->tv_sec += step / 1000000000L;
    if (next->tv_nsec >= 1000000000L) {
        next->tv_nsec -= 1000000000L;
        next->tv_sec += 1;
    }
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, next, NULL) == EINTR &&
           !stop_requested) {
    }
}

/* The ticks, until --ticks, --duration or a signal. */
static void send_loop(const sendtest_opts_t *o, sim_can_t *s, const snake_serpenoid_t *serp,
                      FILE *csv)
{
    float phi[SNAKE_CAN_MAX_JOINTS];
    struct timespec next;
    const double t0 = now_s();
    long k;
    int i;
    clock_gettime(CLOCK_MONOTONIC, &next);
    for (k = 0; k < o->ticks && !stop_requested; ++k) {
        double t = (double)k * 0.01; /* simulated time at the 10 ms control period */
        if (snake_serpenoid_refs(serp, (float)t, (uint16_t)o->joints, phi) != SNAKE_OK) {
            fprintf(stderr, "can_sendtest: serpenoid refused t = %.2f s\n", t);
            break;
        }
        if (k == o->nan_at) {
            phi[0] = (float)nan("");
        }
        (void)sim_can_publish(s, phi, (uint16_t)o->joints, SNAKE_CAN_MODE_RUN, SNAKE_OK);
        if (csv != NULL) {
            fprintf(csv, "%.4f", t);
            for (i = 0; i < o->joints; ++i) {
                fprintf(csv, ",%.9g", (double)phi[i]);
            }
            fprintf(csv, "\n");
        }
        if (o->duration > 0.0 && now_s() - t0 >= o->duration) {
            break;
        }
        if (o->rate > 0.0) {
            wait_period(&next, o->rate);
        }
    }
}

static void report(const sim_can_t *s, double seconds)
{
    char line[256];
    sim_can_summary(s, line, sizeof line);
    fprintf(stderr, "%s\n", line);
    printf("ticks=%lu sent=%llu dropped=%llu rejected=%llu errors=%llu last_errno=%s seconds=%.3f "
           "fps=%.0f\n",
           (unsigned long)s->tx.tick, (unsigned long long)s->sent, (unsigned long long)s->dropped,
           (unsigned long long)s->rejected, (unsigned long long)s->sock.errors,
           s->sock.last_errno == ENOBUFS  ? "ENOBUFS"
           : s->sock.last_errno == EAGAIN ? "EAGAIN"
           : s->sock.last_errno == 0      ? "0"
                                          : "other",
           seconds, (seconds > 0.0) ? (double)s->sent / seconds : 0.0);
}

int main(int argc, char **argv)
{
    sendtest_opts_t o = {NULL, NULL, 9, 500, SNAKE_CAN_DEFAULT_BASE_ID, -1, 100.0, 0.5, 0.0};
    sim_can_t s;
    snake_serpenoid_t serp;
    char err[256];
    FILE *csv = NULL;
    double t0;
    int rc = parse_args(&o, argc, argv);

    if (rc >= 0) {
        return rc;
    }
    if (snake_serpenoid_init(&serp, (float)o.amp, (float)SERP_OMEGA, (float)SERP_DELTA, 0.0f,
                             (float)SERP_LIMIT) != SNAKE_OK) {
        fprintf(stderr, "can_sendtest: bad serpenoid (--amp %g)\n", o.amp);
        return 2;
    }
    if (sim_can_open(&s, o.iface, (uint16_t)o.base, (uint16_t)o.joints, err, sizeof err) !=
        SNAKE_OK) {
        fprintf(stderr, "can_sendtest: %s\n", err);
        return 1;
    }
    (void)sim_can_set_period_us(
        &s, o.rate > 0.0 ? (uint16_t)(1e6 / o.rate > 65535.0 ? 65535.0 : 1e6 / o.rate) : 0u);
    if (o.csv_path != NULL) {
        csv = open_csv(o.csv_path, o.joints);
        if (csv == NULL) {
            sim_can_close(&s);
            return 1;
        }
    }
    signal(SIGINT, on_signal);
    signal(SIGTERM, on_signal);
    t0 = now_s();
    send_loop(&o, &s, &serp, csv);
    if (csv != NULL) {
        fclose(csv);
    }
    report(&s, now_s() - t0);
    sim_can_close(&s);
    return 0;
}
