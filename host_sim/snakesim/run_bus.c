/* SPDX-License-Identifier: MIT
 * run_bus.c - the robot's side of the closed loop over the bus (run.h):
 * --bus-quantize (the controller node in this process, frames handed over
 * in memory) and --plant-can (frames over SocketCAN, the controller is
 * snakectl), lockstep or real time. Order of a tick: sim_bus.h.
 */
#include "run.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "integrator.h"

snake_status_t snake_sim_bus_setup(snake_sim_run_t *r, char *err, size_t errlen)
{
    snake_status_t st;
    const snake_sim_opts_t *o = &r->opts;
    if (!o->bus_quantize && o->plant_can == NULL) return SNAKE_OK;
    st = sim_plant_init(&r->plant, o, &r->jc);
    if (st == SNAKE_OK && o->bus_quantize) st = sim_ctl_init(&r->ctl, o);
    if (o->bus_quantize) {
        sim_fault_init(&r->up, o, 0x55u);
        sim_fault_init(&r->down, o, 0xAAu);
    }
    if (st != SNAKE_OK) {
        snprintf(err, errlen, "the bus nodes rejected the configuration: %s", snake_status_str(st));
    }
    r->bus_on = 1;
    return st;
}

/* Every node holds a fresh reference (any Seq): the real-time start. */
static int all_have_ref(const sim_plant_t *p)
{
    uint16_t i;
    for (i = 0; i < p->n_joints; ++i) {
        if (!p->jn[i].fresh) return 0;
    }
    return 1;
}

/* Lockstep: wait for tick k's references; tick 0 re-sends its feedback
 * every 100 ms so that either side may start first. */
static snake_status_t wait_refs(snake_sim_run_t *r, long k, const snake_canfd_frame_t *fb,
                                size_t nfb, char *err, size_t errlen)
{
    const snake_sim_opts_t *o = &r->opts;
    const double t0 = sim_bus_now(), limit = (k == 0) ? o->start_timeout : o->bus_timeout;
    double resend = t0 + 0.1;
    snake_canfd_frame_t f;
    const int lockstep = o->lockstep;
    while (lockstep ? !sim_plant_have_refs(&r->plant, (uint8_t)(k & 0xFF))
                    : !all_have_ref(&r->plant)) {
        double now = sim_bus_now(), until = t0 + limit;
        int ms, got;
        if (now >= until) {
            snprintf(err, errlen,
                     "%s: no references for tick %ld within %.1f s (is snakectl running on %s?)",
                     lockstep ? "lockstep" : "start", k, limit, o->plant_can);
            r->bus_timed_out = 1;
            return SNAKE_E_IO;
        }
        if (k == 0 && resend < until) until = resend;
        ms = (until > now) ? (int)((until - now) * 1000.0) + 1
                           : 0; /* an overdue re-send: poll only */
        got = sim_bus_recv(&r->link, &f, ms);
        if (got < 0) {
            snprintf(err, errlen, "socketcan: %s: receive failed", o->plant_can);
            r->bus_timed_out = 1;
            return SNAKE_E_IO;
        }
        if (got == 1) sim_plant_rx(&r->plant, &f);
        if (k == 0 && sim_bus_now() >= resend) {
            sim_bus_send(&r->link, fb, nfb);
            resend += lockstep ? 0.1 : o->dt;
        }
    }
    return SNAKE_OK;
}

/* Real time after the start: take whatever has arrived. */
static void drain(snake_sim_run_t *r)
{
    snake_canfd_frame_t f;
    while (sim_bus_recv(&r->link, &f, 0) == 1) sim_plant_rx(&r->plant, &f);
}

static snake_status_t exchange(snake_sim_run_t *r, long k, const snake_canfd_frame_t *fb,
                               size_t nfb, char *err, size_t errlen)
{
    if (r->opts.bus_quantize) {
        snake_canfd_frame_t out[SNAKE_CN_MAX_FRAMES], f;
        size_t n;
        sim_fault_put(&r->up, k, fb, nfb);
        while (sim_fault_get(&r->up, k, &f)) sim_ctl_rx(&r->ctl, &f);
        n = sim_ctl_tick(&r->ctl, k, out);
        sim_fault_put(&r->down, k, out, n);
        while (sim_fault_get(&r->down, k, &f)) sim_plant_rx(&r->plant, &f);
        return SNAKE_OK;
    }
    sim_bus_send(&r->link, fb, nfb);
    if (r->opts.lockstep || k == 0) return wait_refs(r, k, fb, nfb, err, errlen);
    drain(r);
    return SNAKE_OK;
}

snake_status_t snake_sim_tick_bus(snake_sim_run_t *r, long k, char *err, size_t errlen)
{
    const snake_sim_opts_t *o = &r->opts;
    const int n = r->p.n, nj = n - 1;
    const double t = (double)k * o->dt;
    const double theta_bar = snake_model_heading(&r->p, r->x);
    const double theta_ref = snake_sim_sched_at(o, t);
    double phi[SNAKE_SIM_MAX_LINKS], dphi[SNAKE_SIM_MAX_LINKS], u_d[SNAKE_SIM_MAX_LINKS];
    float phi_f[SNAKE_MAX_JOINTS], dphi_f[SNAKE_MAX_JOINTS], u_f[SNAKE_MAX_JOINTS],
        ref_f[SNAKE_MAX_JOINTS];
    snake_canfd_frame_t fb[SIM_BUS_MAX_FRAMES];
    size_t nfb;
    snake_status_t st;
    int i;

    (void)snake_model_joint_angles(&r->p, r->x, phi, dphi);
    for (i = 0; i < nj; ++i) {
        phi_f[i] = (float)phi[i];
        dphi_f[i] = (float)dphi[i];
    }
    nfb = sim_plant_feedback(&r->plant, phi_f, dphi_f, r->x[n - 1], r->x[2 * n + 1], fb);
    st = exchange(r, k, fb, nfb, err, errlen);
    if (st != SNAKE_OK) return st;
    sim_plant_torques(&r->plant, phi_f, dphi_f, u_f, ref_f);
    for (i = 0; i < nj; ++i) u_d[i] = (double)u_f[i];
    /* the row: the references the joint nodes acted on; no controller internals (NULL) */
    snake_sim_log_row(&r->log, &r->p, t, r->x, theta_bar, theta_ref, ref_f, phi, u_d, NULL);
    st = snake_integrate_substeps(o->integrator, &r->p, t, r->x, u_d, o->dt, o->substeps, r->x);
    if (st == SNAKE_OK && !snake_sim_state_sane(r->x, n)) st = SNAKE_E_NONFINITE;
    if (st != SNAKE_OK) {
        snprintf(err, errlen, "the simulated state diverged (%s) at t = %.2f s; stopping",
                 snake_model_strerror(st), t + o->dt);
        return SNAKE_E_NONFINITE;
    }
    return SNAKE_OK;
}

void snake_sim_bus_summary(const snake_sim_run_t *r, char *buf, size_t len)
{
    const long *s = r->plant.state_ticks;
    if (r->opts.plant_can != NULL) {
        snprintf(buf, len,
                 "bus %s (%s%s): frames sent %llu, received %llu, dropped %llu; "
                 "joint-ticks OK %ld, STALE_REF %ld, SAFE_HOLD %ld, LIMP %ld, FAULT %ld",
                 r->opts.plant_can, r->opts.lockstep ? "lockstep" : "realtime",
                 r->opts.can_fd ? ", CAN FD" : "", (unsigned long long)r->link.sent,
                 (unsigned long long)r->link.received, (unsigned long long)r->link.dropped, s[0],
                 s[1], s[2], s[3], s[4]);
    } else {
        snprintf(buf, len,
                 "bus-quantize%s: joint-ticks OK %ld, STALE_REF %ld, SAFE_HOLD %ld, LIMP %ld, "
                 "FAULT %ld; "
                 "frames lost %llu of %llu up, %llu of %llu down; controller ticks with stale "
                 "feedback %ld, stale IMU %ld",
                 r->opts.can_fd ? " (CAN FD)" : "", s[0], s[1], s[2], s[3], s[4],
                 (unsigned long long)r->up.lost, (unsigned long long)r->up.sent,
                 (unsigned long long)r->down.lost, (unsigned long long)r->down.sent,
                 r->ctl.ticks_fb_stale, r->ctl.ticks_imu_stale);
    }
}
