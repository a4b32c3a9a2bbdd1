/* SPDX-License-Identifier: MIT
 * snakectl - the head controller on a CAN bus: the firmware's controller
 * node (snake/ctrl_node.h) with the scenario's controller (the motion
 * generator, ...), fed only from the bus (joint feedback and the IMU). The
 * other side is the robot: snakesim --plant-can on the same bus, or a
 * real one (docs/bus.md).
 *
 *   snakectl --scenario lateral-undulation --can vcan0 [--lockstep|--realtime]
 *            [--ctl-csv F] [snakesim's scenario, controller and bus options]
 *
 * Lockstep (default): tick k runs when the feedback of every joint and the
 * IMU frame of tick k have arrived (FbCounter = k mod 16, ImuCounter = k mod
 * 256); the first tick waits up to --start-timeout (default 30 s), every
 * other one up to --bus-timeout (default 5 s). Real time: start on the first
 * IMU frame (same start-up wait), then one tick per period on whatever has
 * arrived. Both sides must be given the same scenario options (--duration, ...).
 *
 * --ctl-csv F: per tick t, theta_ref, theta_bar (the estimate used), heading
 * estimate, health flags, stale joints, IMU age, phi_ref_1.. (all or
 * nothing, host_sim/common/sim_out.h: an unfinished run leaves F as it was).
 *
 * Exit status (host_sim/common/sim_exit.h): 0 done; 2 invalid arguments; 4
 * the CAN interface or the --ctl-csv file could not be opened or written; 6
 * the robot's frames did not come in time (lockstep / start-up time-out);
 * 130 interrupted (SIGINT / SIGTERM).
 */
#include <errno.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "options.h"
#include "sim_bus.h"
#include "sim_exit.h"
#include "sim_out.h"

/* snakectl's own options; the scenario, controller and bus ones are
 * snakesim's (snake_sim_shared_blocks), and snakesim's other options are
 * refused by name. */
static const opt_row_t ctl_rows[] = {
    {.name = "--can",
     .kind = OPT_IFACE,
     .arg = "IFACE",
     .offset = offsetof(snake_sim_opts_t, can_iface),
     .deflt = "none: required",
     .group = SNAKE_SIM_GROUP_BUS,
     .help = "the bus to the robot (snakesim --plant-can IFACE on the other side)"},
    {.name = "--ctl-csv",
     .kind = OPT_FILE,
     .arg = "FILE",
     .offset = offsetof(snake_sim_opts_t, ctl_csv),
     .group = SNAKE_SIM_GROUP_BUS,
     .help = "per tick: t, theta_ref, the theta_bar used, the heading estimate, health "
             "flags, stale joints, feedback and IMU ages, phi_ref_1.."},
};

/* snakesim's shared blocks, then ctl_rows (main) */
static opt_block_t ctl_blocks[SNAKE_SIM_N_SHARED_BLOCKS + 1];

static opt_table_t ctl_table = {
    .prog = "snakectl",
    .usage = "usage: snakectl --scenario NAME --can IFACE [--lockstep|--realtime] [--ctl-csv F] "
             "[options]\n"
             "The controller node on SocketCAN; the robot is snakesim --plant-can IFACE\n"
             "(docs/bus.md). Give both sides the same scenario options (--duration, ...).\n",
    .epilog = "Exit status: 0 done; 2 invalid arguments; 4 the CAN interface or the --ctl-csv\n"
              "file failed; 6 the robot's frames did not come in time; 130 interrupted.\n",
    .n_blocks = SNAKE_SIM_N_SHARED_BLOCKS + 1,
    .groups = snake_sim_groups,
    .n_groups = SNAKE_SIM_N_GROUPS,
    .where_names = snake_sim_where_names,
    .n_where = SNAKE_SIM_AT_COUNT,
    .n_foreign = SNAKE_SIM_N_OWN_BLOCKS,
    .foreign_why = "snakesim's (the robot's side)",
};

/* Where snakectl is: on the bus, the other side over SocketCAN, the controller node here. */
#define CTL_CONTEXT \
    (SNAKE_SIM_AT_BUS | SNAKE_SIM_AT_SOCKET | SNAKE_SIM_AT_CTLNODE | SNAKE_SIM_AT_CAN)

typedef struct {
    snake_sim_opts_t opts;
    sim_ctl_t ctl;
    sim_bus_link_t link;
    sim_out_t csv; /* --ctl-csv; .f NULL when off */
    long ticks;
} snakectl_t;

static int fail(int code, const char *msg)
{
    fprintf(stderr, "snakectl: %s\n", msg);
    return code;
}

static int open_csv(snakectl_t *s, char *err, size_t errlen)
{
    int i;
    if (s->opts.ctl_csv == NULL) return 1;
    if (sim_out_open(&s->csv, s->opts.ctl_csv, err, errlen) != 0) return 0;
    fprintf(s->csv.f,
            "t,theta_ref,theta_bar_used,heading_est,flags,n_stale,first_stale,imu_age,fb_age_max");
    for (i = 1; i < s->opts.links; ++i) fprintf(s->csv.f, ",phi_ref_%d", i);
    fprintf(s->csv.f, "\n");
    return 1;
}

static void csv_row(snakectl_t *s, long k)
{
    const snake_can_health_t *h = &s->ctl.cn.health;
    const double t = (double)k * s->opts.dt;
    int i;
    if (s->csv.f == NULL) return;
    fprintf(s->csv.f, "%.4f,%.9g,%.9g,%.9g,%u,%u,%u,%u,%u", t, snake_sim_sched_at(&s->opts, t),
            (double)s->ctl.theta_bar, (double)h->heading, h->flags, h->n_stale, h->first_stale,
            h->imu_age, h->fb_age_max);
    for (i = 0; i < s->opts.links - 1; ++i) fprintf(s->csv.f, ",%.7g", (double)s->ctl.phi_ref[i]);
    fprintf(s->csv.f, "\n");
    (void)sim_out_check(&s->csv);
}

/* ok: the run succeeded, so the file is finished and renamed; else it is
 * removed. 0 (with the line in err) if finishing it failed. */
static int close_csv(snakectl_t *s, int ok, char *err, size_t errlen)
{
    if (!ok) {
        sim_out_abort(&s->csv);
        return 1;
    }
    return sim_out_close(&s->csv, err, errlen) == 0;
}

/* Wait until tick k's frames are in (lockstep) or the first IMU frame (real-time start). */
static int wait_tick(snakectl_t *s, long k, char *err, size_t errlen)
{
    const double t0 = sim_bus_now(), limit = (k == 0) ? s->opts.start_timeout : s->opts.bus_timeout;
    snake_canfd_frame_t f;
    while (s->opts.lockstep ? !snake_cn_have_tick(&s->ctl.cn, (uint32_t)k) : !s->ctl.cn.imu_have) {
        double left = t0 + limit - sim_bus_now();
        int got;
        if (left <= 0.0) {
            snprintf(err, errlen,
                     "%s: no feedback for tick %ld within %.1f s (is snakesim --plant-can running "
                     "on %s?)",
                     s->opts.lockstep ? "lockstep" : "start", k, limit, s->opts.can_iface);
            return 0;
        }
        got = sim_bus_recv(&s->link, &f, (int)(left * 1000.0) + 1);
        if (got < 0) {
            snprintf(err, errlen, "socketcan: %s: receive failed", s->opts.can_iface);
            return 0;
        }
        if (got == 1) sim_ctl_rx(&s->ctl, &f);
    }
    return 1;
}

static void sleep_until(struct timespec *next, double dt)
{
    next->tv_nsec += (long)(dt * 1e9);
    while (next->tv_nsec >= 1000000000L) {
        next->tv_nsec -= 1000000000L;
        next->tv_sec++;
    }
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, next, NULL) == EINTR) {
    }
}

static int run(snakectl_t *s, char *err, size_t errlen)
{
    snake_canfd_frame_t out[SNAKE_CN_MAX_FRAMES], f;
    struct timespec next;
    long k;
    for (k = 0; k < s->ticks; ++k) {
        size_t n;
        if (s->opts.lockstep || k == 0) {
            if (!wait_tick(s, k, err, errlen)) return 0;
        } else {
            while (sim_bus_recv(&s->link, &f, 0) == 1) sim_ctl_rx(&s->ctl, &f);
        }
        if (k == 0) clock_gettime(CLOCK_MONOTONIC, &next);
        n = sim_ctl_tick(&s->ctl, k, out);
        sim_bus_send(&s->link, out, n);
        csv_row(s, k);
        if (!s->opts.lockstep) sleep_until(&next, s->opts.dt);
    }
    return 1;
}

int main(int argc, char **argv)
{
    static snakectl_t s;
    char err[512];
    snake_status_t st;
    int ok;
    (void)sim_out_catch_signals("snakectl");
    /* not constant expressions in C99 */
    memcpy(ctl_blocks, snake_sim_shared_blocks, sizeof snake_sim_shared_blocks);
    ctl_blocks[SNAKE_SIM_N_SHARED_BLOCKS].rows = ctl_rows;
    ctl_blocks[SNAKE_SIM_N_SHARED_BLOCKS].n = sizeof ctl_rows / sizeof ctl_rows[0];
    ctl_table.blocks = ctl_blocks;
    ctl_table.foreign = snake_sim_own_blocks;
    if (snake_sim_opts_parse_table(&ctl_table, CTL_CONTEXT, &s.opts, argc, argv, err, sizeof err) !=
        SNAKE_OK) {
        return fail(SIM_EXIT_ARGS, err);
    }
    if (s.opts.help) {
        if (snake_sim_print_help(stdout, &ctl_table, s.opts.help) != 0)
            return fail(SIM_EXIT_IO, "cannot write the usage text");
        return SIM_EXIT_DONE;
    }
    if (s.opts.can_iface == NULL)
        return fail(SIM_EXIT_ARGS, "--can IFACE is required (see snakectl --help)");
    st = sim_ctl_init(&s.ctl, &s.opts);
    if (st != SNAKE_OK) {
        snprintf(err, sizeof err, "the controller rejected the configuration: %s",
                 snake_status_str(st));
        return fail(SIM_EXIT_ARGS, err);
    }
    s.ticks = (long)(s.opts.duration / s.opts.dt + 0.5);
    if (sim_bus_open(&s.link, s.opts.can_iface, s.opts.can_fd, err, sizeof err) != SNAKE_OK)
        return fail(SIM_EXIT_IO, err);
    if (!open_csv(&s, err, sizeof err)) {
        sim_bus_close(&s.link);
        return fail(SIM_EXIT_IO, err);
    }
    ok = run(&s, err, sizeof err);
    sim_bus_close(&s.link);
    if (!ok) {
        (void)close_csv(&s, 0, err, sizeof err);
        return fail(SIM_EXIT_BUS, err);
    }
    if (!close_csv(&s, 1, err, sizeof err)) return fail(SIM_EXIT_IO, err);
    if (!s.opts.quiet) {
        fprintf(stderr,
                "snakectl: %s, N = %d, %ld ticks (%s%s): frames sent %llu, received %llu, dropped "
                "%llu; "
                "feedback %lu, IMU %lu, duplicates %lu, bad %lu; ticks with stale feedback %ld, "
                "stale IMU %ld; "
                "controller refusals %ld\n",
                snake_sim_scenario_name(s.opts.scenario), s.opts.links, s.ticks,
                s.opts.lockstep ? "lockstep" : "realtime", s.opts.can_fd ? ", CAN FD" : "",
                (unsigned long long)s.link.sent, (unsigned long long)s.link.received,
                (unsigned long long)s.link.dropped, (unsigned long)s.ctl.cn.fb_frames,
                (unsigned long)s.ctl.cn.imu_frames, (unsigned long)s.ctl.cn.dup_frames,
                (unsigned long)s.ctl.cn.bad_frames, s.ctl.ticks_fb_stale, s.ctl.ticks_imu_stale,
                s.ctl.ctrl_errors);
    }
    return SIM_EXIT_DONE;
}
