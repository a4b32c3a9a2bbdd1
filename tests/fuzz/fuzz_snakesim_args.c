/* SPDX-License-Identifier: MIT
 * fuzz_snakesim_args.c - libFuzzer target for snakesim's argument parser
 * (host_sim/snakesim/options.c): the input is an argument list, arguments
 * separated by NUL bytes (at most 64; argv[0] is "snakesim"). The parser
 * and the set-up it feeds (model parameters, controller configuration) are
 * called; the simulation is not run, nothing is opened.
 *
 * Invariants checked (abort() on a violation, so libFuzzer keeps the input):
 * - the status is SNAKE_OK or SNAKE_E_RANGE;
 * - on SNAKE_E_RANGE the message is non-empty, NUL-terminated inside the
 *   buffer, one line (no control characters);
 * - on SNAKE_OK (not --help) every option is in its documented range: links
 *   2..64, a run of at least one tick, a schedule of 1..16 points with
 *   increasing times, finite numbers, file names non-empty and distinct,
 *   pointing into argv, values never an option ("--...");
 * - parsing is deterministic (a second parse gives the same options);
 * - snake_sim_setup returns SNAKE_OK or a status with a message.
 *
 *   make fuzz FUZZ_SECONDS=300     (mk/70-fuzz.mk)
 */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "options.h"
#include "run.h"
#include "snake/can_msg.h"
#include "snake/config.h"

#define MAX_ARGS  64
#define MAX_BYTES 4096

static void check(int ok)
{
    if (!ok) abort();
}

static int one_line(const char *err, size_t len)
{
    size_t i;
    for (i = 0; i < len && err[i] != '\0'; ++i) {
        if ((unsigned char)err[i] < 0x20u || err[i] == 0x7f) return 0;
    }
    return i > 0u && i < len;
}

/* p is NULL, or one of argv[1..argc-1], non-empty and not an option. */
static int an_argument(const char *p, int argc, char **argv)
{
    int i;
    if (p == NULL) return 1;
    for (i = 1; i < argc; ++i) {
        if (p == argv[i]) return p[0] != '\0' && strncmp(p, "--", 2) != 0;
    }
    return 0;
}

static void check_opts(const snake_sim_opts_t *o, int argc, char **argv)
{
    const double *d[] = {&o->half_length, &o->mass,       &o->mu_t,          &o->mu_n,
                         &o->c_t,         &o->c_n,        &o->coulomb_eps,   &o->v_shape,
                         &o->duration,    &o->dt,         &o->k_theta,       &o->kp,
                         &o->kd,          &o->u_max,      &o->joint_limit,   &o->serp_amp,
                         &o->serp_omega,  &o->serp_delta, &o->serp_k_offset, &o->roll_s,
                         &o->max_refused};
    size_t i;
    int k;
    for (i = 0; i < sizeof d / sizeof d[0]; ++i) check(isfinite(*d[i]));
    check((int)o->scenario >= 0 && o->scenario < SNAKE_SC_COUNT);
    check(o->links >= 2 && o->links <= SNAKE_MAX_LINKS);
    check(o->dt >= 1e-4 && o->dt <= 1.0 && floor(o->duration / o->dt + 0.5) >= 1.0);
    check(o->substeps >= 1 && o->substeps <= 10000);
    check(o->max_refused >= 0.0 && o->max_refused <= 1.0);
    check(o->can_base <= SNAKE_CAN_MAX_BASE_ID);
    check(o->n_sched >= 1 && o->n_sched <= SNAKE_SIM_MAX_SCHED);
    for (k = 1; k < o->n_sched; ++k) check(o->sched[k].t > o->sched[k - 1].t);
    if (o->scenario == SNAKE_SC_ROLLING) check(o->roll_joint >= 0 && o->roll_joint <= o->links);
    check(an_argument(o->csv, argc, argv) && an_argument(o->curve_csv, argc, argv));
    check(an_argument(o->can_iface, argc, argv));
    check(o->csv == NULL || o->curve_csv == NULL || strcmp(o->csv, o->curve_csv) != 0);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static snake_sim_run_t r;
    static snake_sim_opts_t again;
    static char buf[MAX_BYTES + 1];
    char *argv[MAX_ARGS + 1];
    char err[512], err2[512];
    int argc = 1;
    size_t i, start = 0;
    snake_status_t st;

    if (size > MAX_BYTES) return 0;
    memcpy(buf, data, size);
    buf[size] = '\0';
    argv[0] = (char *)"snakesim";
    for (i = 0; i <= size && argc < MAX_ARGS; ++i) {
        if (i == size || buf[i] == '\0') {
            if (i > start || i < size) argv[argc++] = &buf[start];
            start = i + 1;
        }
    }
    argv[argc] = NULL;

    memset(err, 'x', sizeof err);
    st = snake_sim_opts_parse(&r.opts, argc, argv, err, sizeof err);
    check(st == SNAKE_OK || st == SNAKE_E_RANGE);
    if (st != SNAKE_OK) {
        check(one_line(err, sizeof err));
        return 0;
    }
    if (r.opts.help) return 0;
    check_opts(&r.opts, argc, argv);
    check(snake_sim_opts_parse(&again, argc, argv, err2, sizeof err2) == SNAKE_OK);
    check(memcmp(&again, &r.opts, sizeof again) == 0);
    memset(err, 0, sizeof err);
    st = snake_sim_setup(&r, err, sizeof err);
    check(st == SNAKE_OK || one_line(err, sizeof err));
    return 0;
}
