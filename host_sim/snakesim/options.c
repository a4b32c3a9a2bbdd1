/* SPDX-License-Identifier: MIT
 * options.c - snakesim's command line (options.h): the defaults, the checks
 * across options, and the parse over the table of options_table.c.
 */
#include "options.h"

#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>

#include "env.h"
#include "integrator.h"
#include "model.h"
#include "sim_out.h"
#include "snake/can_bus.h"
#include "snake/can_msg.h"
#include "snake/config.h"
#include "snake/ctrl_node.h"
#include "snake/envmap.h"
#include "snake/motion.h"

#define DEG SNAKE_SIM_DEG

static void obstacle_defaults(snake_sim_opts_t *o, snake_sim_scenario_t sc);

/* Where the checks report. */
typedef struct {
    const opt_table_t *t;
    snake_sim_opts_t *o;
    char *err;
    size_t errlen;
} check_t;

static snake_status_t fail(check_t *ps, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 2, 3)))
#endif
    ;

/* A usage error: the message, then a pointer to --help. */
static snake_status_t fail(check_t *ps, const char *fmt, ...)
{
    char msg[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(msg, sizeof msg, fmt, ap);
    va_end(ap);
    (void)opt_error(ps->t, ps->err, ps->errlen, "%s", msg);
    return SNAKE_E_RANGE;
}

double snake_sim_sched_at(const snake_sim_opts_t *o, double t)
{
    double r = 0.0;
    int i;
    if (o == NULL) return 0.0;
    for (i = 0; i < o->n_sched; ++i) {
        if (t >= o->sched[i].t) r = o->sched[i].ref;
    }
    return r;
}

snake_status_t snake_sim_opts_default(snake_sim_opts_t *o, snake_sim_scenario_t sc)
{
    if (o == NULL) return SNAKE_E_NULL;
    if ((int)sc < 0 || sc >= SNAKE_SC_COUNT) return SNAKE_E_RANGE;
    memset(o, 0, sizeof *o);
    o->scenario = sc;
    o->links = (sc == SNAKE_SC_CONCERTINA) ? 20 : 10;
    o->half_length = 0.1;
    o->mass = 1.0;
    o->friction = SNAKE_FRICTION_COULOMB;
    o->pose_mu_t = o->pose_mu_n = -1.0; /* the run's */
    o->mu_t = 0.1;
    /* Concertina: isotropic, as in the paper. Planar lateral rolling: the
     * paper gives no ground; a rolling body meets little sideways sliding
     * friction, and with mu_n = 1 the middle of a 2 m body cannot follow the
     * arc at the joint gains a 100 Hz loop allows (total bend 28 deg of 80),
     * so it gets the same isotropic 0.1 (bend 65 deg of 80). */
    o->mu_n = (sc == SNAKE_SC_CONCERTINA || sc == SNAKE_SC_ROLLING) ? 0.1 : 1.0;
    o->c_t = 0.5;
    o->c_n = 3.0;
    o->coulomb_eps = SNAKE_SIM_DEFAULT_COULOMB_EPS;
    o->v_shape = (sc == SNAKE_SC_CONCERTINA) ? 0.20 : 0.15;
    o->duration = (sc == SNAKE_SC_ROLLING) ? 16.0 : (sc == SNAKE_SC_CONCERTINA ? 60.0 : 70.0);
    o->dt = 0.01;
    o->substeps = SNAKE_SIM_DEFAULT_SUBSTEPS;
    o->integrator = SNAKE_INT_ODE3;
    o->step_fixed = 0;
    o->step_tol = SNAKE_ADAPT_DEFAULT_TOL;
    o->step_min = SNAKE_ADAPT_DEFAULT_H_MIN;
    o->k_theta = (sc == SNAKE_SC_CONCERTINA) ? 0.0 : 0.2;
    o->dir_mode = SNAKE_DIR_RELATIVE;
    o->start_mode = SNAKE_START_LEAD_IN;
    o->dc_g = o->dc_k = o->dc_k_i = o->dc_max_turn = -1.0;
    o->n_sched = 1; /* sched[0] = {0 s, 0 rad} */
    if (sc == SNAKE_SC_UNDULATION || sc == SNAKE_SC_SERPENOID) {
        o->sched[1].t = 30.0;
        o->sched[1].ref = 45.0 * DEG;
        o->n_sched = 2;
    }
    o->kp = SNAKE_SIM_DEFAULT_KP;
    o->kd = SNAKE_SIM_DEFAULT_KD;
    o->u_max = 20.0;
    o->joint_limit = 90.0 * DEG;
    o->serp_amp = 30.0 * DEG;
    o->serp_omega = 70.0 * DEG;
    o->serp_delta = 40.0 * DEG;
    o->serp_k_offset = 0.5;
    o->serp_max_offset = 30.0 * DEG;
    o->roll_joint = -1; /* N / 2 unless given */
    o->roll_s = 1.0;
    obstacle_defaults(o, sc);
    o->can_base = SNAKE_CAN_DEFAULT_BASE_ID;
    o->bus_timeout = 5.0;
    o->start_timeout = 30.0;
    o->imu_seed = 1;
    o->t_hold = 5;
    o->t_limp = 50;
    o->stale_ticks = 5;
    o->bus_seed = 1;
    return SNAKE_OK;
}

/* The simulator's own values for the adaptive generator, where they differ
 * from the firmware's snake_env_config_default (every other --adapt-* default
 * is the firmware's, for the default 0.2 m link): each with its reason. */
typedef struct {
    size_t offset; /* of the double in snake_sim_opts_t */
    double value;
    const char *why;
} adapt_override_t;

static const adapt_override_t adapt_overrides[] = {
    {offsetof(snake_sim_opts_t, adapt_slack), 0.04,
     "path check slack 4 cm (firmware 0): docs/obstacles.md section 3"},
    {offsetof(snake_sim_opts_t, adapt_fb), -0.5,
     "contact feedback on (firmware 0 = off): docs/obstacles.md section 6"},
    {offsetof(snake_sim_opts_t, adapt_fb_tau), 0.3, "its low-pass (firmware 0): section 6"},
    {offsetof(snake_sim_opts_t, adapt_search_after), 3.0,
     "3 s quiet time (firmware 1000 ticks = 10 s at 100 Hz): the escape's trigger, section 6"},
    {offsetof(snake_sim_opts_t, adapt_escape), 30.0 * DEG,
     "escape on (firmware 0 = off): 34 of 40 training fields, section 6"},
    {offsetof(snake_sim_opts_t, adapt_escape_force), 5.0,
     "escape also below 5 N of contact force (firmware 0): section 6"},
    {offsetof(snake_sim_opts_t, adapt_jam), 3.0,
     "jams on, 3-s window (firmware 0 = off), the back-off ramped: docs/obstacles.md section 3"},
    {offsetof(snake_sim_opts_t, adapt_go), 0.08,
     "the plain gait while the ground propels (firmware 0 = off): section 3"},
};

/* The adaptive generator's defaults: the firmware's, then the overrides. */
static void adapt_defaults(snake_sim_opts_t *o)
{
    snake_env_config_t e;
    size_t i;
    (void)snake_env_config_default(&e, (float)(2.0 * o->half_length));
    o->adapt_lead = (double)e.lead_max;
    o->adapt_press = (double)e.press;
    o->adapt_behind = (double)e.behind;
    o->adapt_support = (int)e.support_min;
    o->adapt_at = 0; /* apex, as the training fields of docs/obstacles.md section 6 (the
                      * firmware's default is flank, the smaller env tick) */
    o->adapt_adv_max = (double)e.adv_max;
    o->adapt_lat_max = (double)e.lat_max;
    o->adapt_slack = (double)e.slack;
    o->adapt_fb = (double)e.fb_gain;
    o->adapt_fb_force = (double)e.fb_force;
    o->adapt_fb_tau = (double)e.fb_tau;
    o->adapt_search = (double)e.search_gain;
    o->adapt_search_after = (double)e.search_ticks * o->dt;
    o->adapt_escape = (double)e.escape_amp;
    o->adapt_escape_delta = (double)e.escape_delta;
    o->adapt_escape_blend = (double)e.escape_blend;
    o->adapt_escape_force = (double)e.escape_force;
    o->adapt_escape_omega = (double)e.escape_omega;
    o->adapt_escape_k = (double)e.escape_k;
    o->adapt_escape_max_off = (double)e.escape_max_off;
    o->adapt_escape_tau = (double)e.escape_tau;
    {
        snake_env_body_config_t b;
        (void)snake_env_body_config_default(&b, 2u, (float)(2.0 * o->half_length));
        o->adapt_body = 1;
        o->adapt_body_tau = (double)b.tau;
        o->adapt_jam = (double)b.jam_window;
        o->adapt_jam_dist = (double)b.jam_dist;
        o->adapt_jam_force = (double)b.jam_force;
        o->adapt_jam_back = (double)b.jam_back;
        o->adapt_jam_hold = (double)b.jam_hold;
        o->adapt_jam_rate = (double)b.jam_rate;
        o->adapt_go = (double)b.go_speed;
        o->adapt_go_tau = (double)b.go_tau;
        o->adapt_heading_tau = (double)b.heading_tau;
    }
    for (i = 0; i < sizeof adapt_overrides / sizeof adapt_overrides[0]; ++i) {
        memcpy((char *)o + adapt_overrides[i].offset, &adapt_overrides[i].value, sizeof(double));
    }
}

/* --gait reflex: the firmware's defaults for the robot's 0.2 m link at
 * 100 Hz (snake_rfx_config_default), in double; amp and gain tuned on the
 * training fields 21-60 (docs/reflex.md). */
static void reflex_defaults(snake_sim_opts_t *o)
{
    o->reflex_amp = 60.0 * DEG;
    o->reflex_omega = 70.0 * DEG;
    o->reflex_v = 0.2 * 70.0 / 40.0; /* 40 deg between neighbouring joints */
    o->reflex_follow = 0.0;
    o->reflex_gain = -0.6;
    o->reflex_force = 5.0;
    o->reflex_tau = 0.1;
    o->reflex_k = 0.5;
    o->reflex_max_offset = 30.0 * DEG;
}

/* The obstacle scenarios (docs/obstacles.md): peg-field on isotropic
 * ground mu_t = mu_n = 0.2 (the environment is what propels the robot),
 * heading 0 (straight through), 60 s; corridor: concertina between two
 * walls (Coulomb 0.8 at the walls) on the paper's isotropic 0.1. */
static void obstacle_defaults(snake_sim_opts_t *o, snake_sim_scenario_t sc)
{
    o->gait = sc == SNAKE_SC_CORRIDOR ? SNAKE_SC_CONCERTINA : SNAKE_SC_UNDULATION;
    o->adapt = 0;
    o->prior = SNAKE_SIM_PRIOR_SENSOR;
    o->seed = -1;
    o->density = 2.0;
    o->field_gen = SNAKE_SIM_FIELD_DARTS;
    o->field_length = 4.0;
    o->corridor_width = 0.55;
    o->link_radius = SNAKE_WORLD_DEFAULT_R_LINK; /* world.h: the defaults live there */
    o->mu_obstacle = SNAKE_WORLD_DEFAULT_MU;
    o->k_contact = SNAKE_WORLD_DEFAULT_K;
    o->c_contact = SNAKE_WORLD_DEFAULT_C;
    o->contact_noise = 0.0;
    o->contact_threshold = 0.5;
    o->sensor_range = 1.0;
    adapt_defaults(o);
    reflex_defaults(o);
    if (sc == SNAKE_SC_PEG_FIELD) {
        o->mu_t = 0.2;
        o->mu_n = 0.2;
        /* twice the flat default: measured on fields 21-60 (docs/obstacles.md) */
        o->v_shape = 0.30;
        o->duration = 60.0;
        o->n_sched = 1;
    } else if (sc == SNAKE_SC_CORRIDOR) {
        o->links = 20;
        o->mu_t = 0.1;
        o->mu_n = 0.1;
        o->v_shape = 0.20;
        o->k_theta = 0.0;
        o->duration = 60.0;
        o->n_sched = 1;
        o->mu_obstacle = 0.8; /* the channel's walls grip: concertina anchors on them */
    }
}

int snake_sim_ctrl_kind(const snake_sim_opts_t *o)
{
    if (o->scenario == SNAKE_SC_PEG_FIELD || o->scenario == SNAKE_SC_CORRIDOR) return o->gait;
    return (int)o->scenario;
}

long snake_sim_bus_delay_ticks(const snake_sim_opts_t *o)
{
    if (o == NULL || !(o->dt > 0.0)) return 0;
    return (long)ceil(o->bus_latency / o->dt - 1e-9);
}

/* --bus-quantize: the frames in flight fit the in-process queue. */
static snake_status_t check_queue(check_t *ps)
{
    const snake_sim_opts_t *o = ps->o;
    const long per_tick =
        o->links > (int)SNAKE_CN_MAX_FRAMES ? o->links : (long)SNAKE_CN_MAX_FRAMES;
    const long need = (snake_sim_bus_delay_ticks(o) + 1) * per_tick;
    if (!o->bus_quantize || need <= SNAKE_SIM_BUS_QUEUE) return SNAKE_OK;
    return fail(ps,
                "--bus-latency-ms: %g ms at --dt %g s keeps up to %ld frames in flight (%ld a "
                "tick), more than the %d the in-process bus holds: a shorter latency, a longer "
                "--dt or fewer --links",
                o->bus_latency * 1e3, o->dt, need, per_tick, SNAKE_SIM_BUS_QUEUE);
}

/* Checks across options, after all are read: the closed loop's options
 * (docs/bus.md; ctx_fixed has SNAKE_SIM_AT_BUS in snakectl). */
static snake_status_t check_bus(check_t *ps, unsigned ctx_fixed)
{
    snake_sim_opts_t *o = ps->o;
    const int bus = o->plant_can != NULL || o->bus_quantize || (ctx_fixed & SNAKE_SIM_AT_BUS);
    if (o->lockstep && o->realtime) return fail(ps, "--lockstep and --realtime exclude each other");
    if ((o->plant_can != NULL || (ctx_fixed & SNAKE_SIM_AT_SOCKET)) && !o->realtime)
        o->lockstep = 1; /* the default over SocketCAN */
    if (o->t_limp <= o->t_hold) return fail(ps, "--t-limp must be above --t-hold");
    if (!o->bus_quantize && (o->bus_loss > 0.0 || o->bus_latency > 0.0 || o->blackout_len > 0.0)) {
        return fail(ps, "--bus-loss, --bus-latency-ms and --bus-blackout need --bus-quantize");
    }
    if (o->plant_can != NULL && (o->bus_quantize || o->can_iface != NULL)) {
        return fail(ps, "--plant-can excludes --bus-quantize and --can");
    }
    if (bus && (o->scenario == SNAKE_SC_PEG_FIELD || o->scenario == SNAKE_SC_CORRIDOR ||
                o->obstacles != NULL)) {
        return fail(ps,
                    "obstacles are not on the closed-loop bus yet (--plant-can, --bus-quantize)");
    }
    if ((bus || o->can_iface != NULL) &&
        !(o->dt * 1e6 + 0.5 < 65536.0)) { /* found by fuzz_snakesim_args */
        return fail(ps, "--dt: at most 0.065535 s on a CAN bus (the STATUS frame carries the "
                        "period in 16 bits of microseconds)");
    }
    if (bus && o->can_base > SNAKE_CAN_BUS_MAX_BASE_ID) {
        return fail(ps, "--can-base-id: at most 0x%X on the closed-loop bus",
                    (unsigned)SNAKE_CAN_BUS_MAX_BASE_ID);
    }
    return check_queue(ps);
}

/* --adapt on: the windows above the firmware's lower ends, which scale with
 * the link (snake_env_config_default: adv_min 1.5, lat_min 0.5 link lengths;
 * compared in float, as snake_env_init does). */
static snake_status_t check_adapt(check_t *ps)
{
    const snake_sim_opts_t *o = ps->o;
    snake_env_config_t e;
    const float link = (float)(2.0 * o->half_length);
    if (!o->adapt || snake_env_config_default(&e, link) != SNAKE_OK) return SNAKE_OK;
    if (!((float)o->adapt_adv_max > e.adv_min)) {
        return fail(ps,
                    "--adapt-adv-max: %g m is not above the adaptive generator's nearest apex "
                    "ahead, 1.5 link lengths = %g m (--half-length %g)",
                    o->adapt_adv_max, (double)e.adv_min, o->half_length);
    }
    if (!((float)o->adapt_lat_max > e.lat_min)) {
        return fail(ps,
                    "--adapt-lat-max: %g m is not above the adaptive generator's smallest apex "
                    "step across, 0.5 link lengths = %g m (--half-length %g)",
                    o->adapt_lat_max, (double)e.lat_min, o->half_length);
    }
    return SNAKE_OK;
}

/* The peg-field lattice (env.h: a column every 0.5 m, 9 and 8 pegs in turn
 * within |y| <= 2, over 2 N l + 0.5 + --field-length): refused when its
 * columns hold more pegs than the world takes, so it is never cut short. */
static snake_status_t check_lattice(check_t *ps)
{
    const snake_sim_opts_t *o = ps->o;
    const double len = 2.0 * o->links * o->half_length + 0.5 + o->field_length;
    const double cols = floor((len + 1e-9) / 0.5) + 1.0;
    const double pegs = 9.0 * ceil(cols / 2.0) + 8.0 * floor(cols / 2.0);
    if (o->scenario != SNAKE_SC_PEG_FIELD || o->seed >= 0 || pegs <= SNAKE_SIM_MAX_PEGS)
        return SNAKE_OK;
    return fail(ps,
                "--field-length: the lattice over a %.1f m field (--field-length %g, --links %d, "
                "--half-length %g) has up to %.0f pegs, more than the %d the world holds",
                len, o->field_length, o->links, o->half_length, pegs, SNAKE_SIM_MAX_PEGS);
}

static snake_status_t check_all(check_t *ps, unsigned ctx_fixed)
{
    snake_sim_opts_t *o = ps->o;
    /* one name twice (a device such as /dev/null may be shared); other
     * spellings and the other outputs: snake_sim_log_check */
    if (o->csv != NULL && o->curve_csv != NULL && strcmp(o->csv, o->curve_csv) == 0 &&
        sim_out_same_file(o->csv, o->curve_csv)) {
        return fail(ps, "--csv and --curve-csv name the same file '%s'", o->csv);
    }
    if (floor(o->duration / o->dt + 0.5) < 1.0) {
        return fail(ps, "--duration: %g s is less than one control period (--dt %g s)", o->duration,
                    o->dt);
    }
    if (o->adapt && snake_sim_ctrl_kind(o) != SNAKE_SC_UNDULATION) {
        return fail(ps, "--adapt on: needs the lateral-undulation gait (lateral-undulation, "
                        "or peg-field / corridor with --gait lu)");
    }
    if (snake_sim_ctrl_kind(o) == SNAKE_SIM_GAIT_REFLEX &&
        (o->plant_can != NULL || o->bus_quantize || (ctx_fixed & SNAKE_SIM_AT_BUS))) {
        return fail(ps, "--gait reflex: needs the contact sensors in this process (not with "
                        "--plant-can or --bus-quantize)");
    }
    if (snake_sim_ctrl_kind(o) == SNAKE_SIM_GAIT_REFLEX && o->reflex_amp > o->joint_limit) {
        return fail(ps, "--reflex-amp: %g degrees is more than --joint-limit %g degrees",
                    o->reflex_amp / DEG, o->joint_limit / DEG);
    }
    if (o->scenario == SNAKE_SC_ROLLING) {
        if (o->roll_joint < 0) o->roll_joint = o->links / 2; /* the middle joint (5 of 10) */
        if (o->roll_joint > o->links) return fail(ps, "--roll-joint: must be at most --links");
    }
    if (check_adapt(ps) != SNAKE_OK || check_lattice(ps) != SNAKE_OK) return SNAKE_E_RANGE;
    return check_bus(ps, ctx_fixed);
}

unsigned snake_sim_context(const snake_sim_opts_t *o, unsigned ctx_fixed)
{
    const int bus = ctx_fixed & SNAKE_SIM_AT_BUS;
    const int plant = o->plant_can != NULL, quant = o->bus_quantize;
    const int here = !plant, kind = snake_sim_ctrl_kind(o);
    unsigned c = ctx_fixed | (1u << o->scenario);
    if (here && (kind == SNAKE_SC_UNDULATION || kind == SNAKE_SC_CONCERTINA)) {
        c |= SNAKE_SIM_AT_MG;
        if (o->dir_mode == SNAKE_DIR_PREDICTIVE) c |= SNAKE_SIM_AT_PRED;
    }
    if (here && kind == SNAKE_SC_SERPENOID) c |= SNAKE_SIM_AT_SERP;
    if (here && kind == SNAKE_SC_ROLLING) c |= SNAKE_SIM_AT_ROLL;
    if (here && kind == SNAKE_SIM_GAIT_REFLEX) c |= SNAKE_SIM_AT_REFLEX;
    if (o->scenario == SNAKE_SC_PEG_FIELD || o->scenario == SNAKE_SC_CORRIDOR)
        c |= SNAKE_SIM_AT_GAIT;
    if (here && o->adapt) c |= SNAKE_SIM_AT_ADAPT;
    if (here && o->adapt && o->prior == SNAKE_SIM_PRIOR_SENSOR) c |= SNAKE_SIM_AT_SENSOR;
    if ((c & SNAKE_SIM_AT_GAIT) || o->obstacles != NULL) c |= SNAKE_SIM_AT_OBST;
    if (o->seed >= 0) c |= SNAKE_SIM_AT_SEED;
    c |= o->friction == SNAKE_FRICTION_VISCOUS ? SNAKE_SIM_AT_VISCOUS : SNAKE_SIM_AT_COULOMB;
    if (o->csv != NULL) c |= SNAKE_SIM_AT_CSV;
    if (!bus && !plant && !quant) {
        c |= SNAKE_SIM_AT_LOCAL;
        if (kind != SNAKE_SC_SERPENOID && kind != SNAKE_SIM_GAIT_REFLEX) c |= SNAKE_SIM_AT_CURVE;
    }
    if (plant || quant) c |= SNAKE_SIM_AT_BUS | SNAKE_SIM_AT_PLANT;
    if (plant) c |= SNAKE_SIM_AT_SOCKET;
    if (quant) c |= SNAKE_SIM_AT_QUANT | SNAKE_SIM_AT_CTLNODE;
    if (here) c |= SNAKE_SIM_AT_CTRL;
    if (o->pose_log != NULL && (c & SNAKE_SIM_AT_LOCAL)) c |= SNAKE_SIM_AT_POSE;
    if ((c & SNAKE_SIM_AT_BUS) || o->can_iface != NULL) c |= SNAKE_SIM_AT_CAN;
    return c;
}

snake_status_t snake_sim_opts_parse_table(const opt_table_t *t, unsigned ctx_fixed,
                                          snake_sim_opts_t *o, int argc, char **argv, char *err,
                                          size_t errlen)
{
    opt_given_t given;
    check_t ps;
    snake_status_t st;
    int rc;
    if (t == NULL || o == NULL || argv == NULL || err == NULL || errlen == 0u) return SNAKE_E_NULL;
    ps.t = t;
    ps.o = o;
    ps.err = err;
    ps.errlen = errlen;
    err[0] = '\0';
    o->scenario = SNAKE_SC_UNDULATION;
    o->help = 0;
    rc = opt_parse_early(t, o, argc, argv, err, errlen);
    if (rc == OPT_ERROR) return SNAKE_E_RANGE;
    if (rc != OPT_PARSED) {
        o->help = rc;
        return SNAKE_OK;
    }
    (void)snake_sim_opts_default(o, o->scenario);
    if (opt_parse_rest(t, o, argc, argv, &given, err, errlen) != OPT_PARSED) return SNAKE_E_RANGE;
    st = check_all(&ps, ctx_fixed);
    if (st != SNAKE_OK) return st;
    if (opt_check_where(t, &given, snake_sim_context(o, ctx_fixed), err, errlen) != OPT_PARSED)
        return SNAKE_E_RANGE;
    return SNAKE_OK;
}

snake_status_t snake_sim_opts_parse(snake_sim_opts_t *o, int argc, char **argv, char *err,
                                    size_t errlen)
{
    return snake_sim_opts_parse_table(&snake_sim_table, 0u, o, argc, argv, err, errlen);
}

int snake_sim_print_help(FILE *f, const opt_table_t *t, int what)
{
    static snake_sim_opts_t defs[SNAKE_SC_COUNT];
    const void *ptr[SNAKE_SC_COUNT];
    const char *names[SNAKE_SC_COUNT];
    int k;
    if (what == OPT_LIST) return opt_list(f, t);
    for (k = 0; k < SNAKE_SC_COUNT; ++k) {
        (void)snake_sim_opts_default(&defs[k], (snake_sim_scenario_t)k);
        ptr[k] = &defs[k];
        names[k] = snake_sim_scenario_name((snake_sim_scenario_t)k);
    }
    return opt_help(f, t, ptr, names, SNAKE_SC_COUNT, what == OPT_HELP_MARKDOWN);
}
