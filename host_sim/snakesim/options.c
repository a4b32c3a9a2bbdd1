/*
 * options.c - snakesim's command line (options.h).
 */
#include "options.h"

#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdlib.h>
#include <string.h>

#include "integrator.h"
#include "model.h"
#include "snake/can_bus.h"
#include "snake/can_msg.h"
#include "snake/config.h"
#include "snake/motion.h"

#define DEG SNAKE_SIM_DEG

static void obstacle_defaults(snake_sim_opts_t *o, snake_sim_scenario_t sc);

static const char *const scenario_names[SNAKE_SC_COUNT] = {
    "lateral-undulation", "concertina", "lateral-rolling", "serpenoid", "peg-field", "corridor"};

const char *snake_sim_scenario_name(snake_sim_scenario_t sc)
{
    return ((int)sc >= 0 && sc < SNAKE_SC_COUNT) ? scenario_names[sc] : "?";
}

/* The obstacle options' part of the usage text. */
static void usage_obstacles(FILE *f)
{
    fputs(
        "obstacles (docs/obstacles.md):\n"
        "  --obstacles FILE      pegs 'x,y,r' (header line x,y,r) and walls 'x0,y0,x1,y1,r'\n"
        "                        (after a header line x0,y0,x1,y1,r), metres; any scenario\n"
        "  --seed S --density D  peg-field: random non-overlapping pegs, D per m^2\n"
        "                        (default: the regular lattice)\n"
        "  --field-length M      peg-field: how far past the head it goes (default 4)\n"
        "  --corridor-width M    corridor: between the walls (default 0.55)\n"
        "  --gait lu|concertina|serpenoid  peg-field / corridor controller\n"
        "  --adapt on|off        environment-adaptive generator (default off)\n"
        "  --prior sensor|none   adaptive: forward range sensor or contacts only\n"
        "  --adapt-at apex|flank adaptive: obstacles at the apexes (default) or crossings\n"
        "  --sensor-range M      its range from the head (default 1.0)\n"
        "  --adapt-lead M --adapt-press M --adapt-behind M --adapt-support K\n"
        "  --adapt-slack M --adapt-adv-max M --adapt-lat-max M --adapt-fb RAD --adapt-fb-force N\n"
        "  --adapt-fb-tau S --adapt-search K --adapt-search-after S\n"
        "  --adapt-escape DEG --adapt-escape-delta DEG --adapt-escape-blend S\n"
        "                        adaptive: registration, press, windows, support, path slack,\n"
        "                        contact feedback (gain, saturation force, low-pass), search\n"
        "                        (gain, quiet time), escape (serpenoid amplitude, phase shift,\n"
        "                        cross-fade; 0 = off)\n"
        "  --link-radius M       capsule radius of the links (default 0.03)\n"
        "  --mu-obstacle X       Coulomb friction at the obstacles (default 0)\n"
        "  --contact-stiffness K --contact-damping C   Hunt-Crossley law (2e5 N/m, 5 s/m)\n"
        "  --contact-noise N --contact-threshold N     sensing (default 0, 0.5 N)\n"
        "  --contact-log         contact and energy columns even without obstacles\n"
        "  --obstacles-out FILE  write the run's obstacles (the --obstacles format)\n",
        f);
}

/* The bus options' part of the usage text. */
static void usage_bus(FILE *f)
{
    fputs("closed loop over the bus (docs/bus.md):\n"
          "  --plant-can IFACE     be the robot: model + joint nodes + IMU on IFACE, the\n"
          "                        controller is snakectl on the same bus\n"
          "  --lockstep            advance a tick only when the other side's frames arrived\n"
          "                        (default with --plant-can; --realtime instead paces)\n"
          "  --bus-quantize        refs and feedback through the bus codecs, in process\n"
          "  --can-fd              references as CAN FD frames (interface MTU 72)\n"
          "  --bus-timeout S       lockstep wait per tick (default 5)\n"
          "  --start-timeout S     wait for the other side at start (default 30, >= 10)\n"
          "  --imu-noise DEG --imu-bias DEG --imu-seed N   IMU yaw error (default 0, 0, 1)\n"
          "  --t-hold T --t-limp T joint-node watchdog in ticks (default 5, 50)\n"
          "  --stale-ticks T       controller: feedback/IMU stale after T ticks (default 5)\n"
          "  --bus-loss PCT --bus-latency-ms MS --bus-seed N --bus-blackout T:LEN\n"
          "                        --bus-quantize only: seeded frame loss and one-way delay\n"
          "                        in either direction, and a blackout from T for LEN s\n",
          f);
}

void snake_sim_usage(FILE *f)
{
    fprintf(f,
            "usage: snakesim [--scenario NAME] [options]\n"
            "scenarios: lateral-undulation (default; Fig. 7), concertina (Fig. 8),\n"
            "           lateral-rolling (Fig. 9, planar), serpenoid (sinusoidal baseline),\n"
            "           peg-field (pegs ahead, isotropic ground), corridor (two walls)\n"
            "robot and ground:\n"
            "  --links N             links, 2..%d (scenario default 10 or 20)\n"
            "  --half-length M       half link length l in m (default 0.1: 0.2 m links)\n"
            "  --mass KG             link mass (default 1)\n"
            "  --friction coulomb|viscous   (default coulomb)\n"
            "  --mu-t X --mu-n X     Coulomb coefficients\n"
            "  --c-t X --c-n X       viscous coefficients (N s/m)\n"
            "  --coulomb-eps V       sgn regularisation in m/s (default %g)\n"
            "simulation:\n"
            "  --duration S          simulated time (scenario default)\n"
            "  --dt S                control period (default 0.01)\n"
            "  --substeps K          physics steps per control period (default %d)\n"
            "  --integrator ode3|rk4 (default ode3)\n"
            "controller:\n"
            "  --v-shape M/S         head speed along the shape curve\n"
            "  --k-theta K           directional controller gain (18)\n"
            "  --dir-mode relative|absolute|predictive   directional controller: the two\n"
            "                        readings of (18), or the predictive one of\n"
            "                        docs/directional-control.md (default relative)\n"
            "  --dirctl G,K,KI,MAXDEG   predictive controller: turn gain model, loop\n"
            "                        gain, integral gain, largest frame turn per SCP\n"
            "                        (default 0.7,1,0.05,25)\n"
            "  --start paper|lead-in curve start: the paper's (body outside the curve) or a\n"
            "                        straight lead-in, body on the curve, entering (16)\n"
            "                        with half its first half-wave (default paper)\n"
            "  --heading T:DEG[,T:DEG...]     heading reference schedule, e.g. 0:0,30:45\n"
            "  --kp X --kd X --u-max NM       joint controller (15) gains, torque limit\n"
            "  --joint-limit DEG     joint reference limit (default 90)\n"
            "  --serp-amp DEG --serp-omega DEG/S --serp-delta DEG --serp-k-offset K\n"
            "                        serpenoid parameters (defaults 30, 70, 40, 0.5)\n"
            "  --roll-joint J --roll-s S      fixed joint for lateral-rolling (N/2, 1.0)\n"
            "output:\n"
            "  --csv FILE            one row per control tick (columns: docs/simulator.md)\n"
            "  --csv-torques         append the joint torques u_1..u_{N-1} to each row\n"
            "  --curve-csv FILE      the shape curve's Bezier segments as they are made\n"
            "  --can IFACE           publish joint references on SocketCAN (e.g. vcan0)\n"
            "  --can-base-id ID      CAN base identifier (default 0x%X)\n"
            "  --realtime            pace control ticks at wall-clock rate\n"
            "  --quiet               no summary on stderr\n"
            "  --max-refused F       share of ticks the controller may refuse, 0..1\n"
            "                        (default 0: one refused tick fails the run)\n"
            "Integers are decimal (--can-base-id also takes 0x hex); an option's value\n"
            "may not start with \"--\" (write ./--name for such a file).\n"
            "Exit status: 0 done; 2 invalid arguments; 3 the simulated state diverged;\n"
            "4 an output or the CAN interface failed; 5 the controller refused more\n"
            "ticks than --max-refused allows (the outputs are kept); 6 --plant-can: the\n"
            "controller's frames did not come within --start-timeout / --bus-timeout.\n",
            SNAKE_MAX_LINKS, SNAKE_SIM_DEFAULT_COULOMB_EPS, SNAKE_SIM_DEFAULT_SUBSTEPS,
            (unsigned)SNAKE_CAN_DEFAULT_BASE_ID);
    usage_obstacles(f);
    usage_bus(f);
}

/* The parser's state: where a message goes. */
typedef struct {
    snake_sim_opts_t *o;
    char *err;
    size_t errlen;
} parser_t;

/* A usage error: the message, then a pointer to --help. */
static snake_status_t fail(parser_t *ps, const char *fmt, ...)
{
    va_list ap;
    size_t len;
    va_start(ap, fmt);
    vsnprintf(ps->err, ps->errlen, fmt, ap);
    va_end(ap);
    len = strlen(ps->err);
    snprintf(ps->err + len, ps->errlen - len, " (see snakesim --help)");
    return SNAKE_E_RANGE;
}

/* 1 if s is made of the characters of a plain decimal number only (no
 * white space, hex, inf or nan, which strtod would take). */
static int plain_decimal(const char *s, int allow_real)
{
    const char *ok = allow_real ? "0123456789+-.eE" : "0123456789+-";
    if (*s == '\0') return 0;
    for (; *s != '\0'; ++s) {
        if (strchr(ok, *s) == NULL) return 0;
    }
    return 1;
}

static snake_status_t parse_num(parser_t *ps, const char *opt, const char *s, double lo, double hi,
                                double *out)
{
    char *end;
    double v;
    errno = 0;
    v = strtod(s, &end);
    if (!plain_decimal(s, 1) || end == s || *end != '\0' || errno != 0 || !isfinite(v) || v < lo ||
        v > hi) {
        snprintf(ps->err, ps->errlen, "%s: expected a number in [%g, %g], got '%s'", opt, lo, hi,
                 s);
        return SNAKE_E_RANGE;
    }
    *out = v;
    return SNAKE_OK;
}

/* A decimal integer (a count: "010" is ten); with hex_ok also 0x hex (a CAN
 * identifier). */
static snake_status_t parse_int_base(parser_t *ps, const char *opt, const char *s, int lo, int hi,
                                     int hex_ok, int *out)
{
    char *end;
    long v;
    const int hex = hex_ok && s[0] == '0' && (s[1] == 'x' || s[1] == 'X');
    errno = 0;
    v = strtol(s, &end, hex ? 16 : 10);
    if ((hex ? !isxdigit((unsigned char)s[2]) : !plain_decimal(s, 0)) || end == s || *end != '\0' ||
        errno != 0 || v < lo || v > hi) {
        snprintf(ps->err, ps->errlen, "%s: expected an integer in %d..%d, got '%s'", opt, lo, hi,
                 s);
        return SNAKE_E_RANGE;
    }
    *out = (int)v;
    return SNAKE_OK;
}

static snake_status_t parse_int(parser_t *ps, const char *opt, const char *s, int lo, int hi,
                                int *out)
{
    return parse_int_base(ps, opt, s, lo, hi, 0, out);
}

static snake_status_t parse_sched(parser_t *ps, const char *s)
{
    snake_sim_opts_t *o = ps->o;
    char buf[512];
    char *tok, *save = NULL;
    if (strlen(s) >= sizeof buf) return fail(ps, "--heading: schedule too long");
    strcpy(buf, s);
    o->n_sched = 0;
    for (tok = strtok_r(buf, ",", &save); tok != NULL; tok = strtok_r(NULL, ",", &save)) {
        snake_sim_sched_pt_t *pt = &o->sched[o->n_sched];
        char *colon = strchr(tok, ':');
        if (colon == NULL || o->n_sched >= SNAKE_SIM_MAX_SCHED) {
            return fail(ps, "--heading: expected T:DEG[,T:DEG...] (at most 16), got '%s'", s);
        }
        *colon = '\0';
        if (parse_num(ps, "--heading (time)", tok, 0.0, 1e9, &pt->t) != SNAKE_OK ||
            parse_num(ps, "--heading (degrees)", colon + 1, -360.0, 360.0, &pt->ref) != SNAKE_OK) {
            return SNAKE_E_RANGE;
        }
        pt->ref *= DEG;
        if (o->n_sched > 0 && pt->t <= o->sched[o->n_sched - 1].t) {
            return fail(ps, "--heading: times must increase, got '%s'", s);
        }
        o->n_sched++;
    }
    if (o->n_sched == 0) return fail(ps, "--heading: empty schedule");
    return SNAKE_OK;
}

int snake_sim_ctrl_kind(const snake_sim_opts_t *o)
{
    if (o->scenario == SNAKE_SC_PEG_FIELD || o->scenario == SNAKE_SC_CORRIDOR) return o->gait;
    return (int)o->scenario;
}

/* --dirctl G,K,KI,MAXDEG: four numbers; the firmware checks their ranges
 * (snake_dirctl_config_check), so a value it refuses exits 2 at set-up. */
static snake_status_t parse_dirctl(parser_t *ps, const char *s)
{
    snake_sim_opts_t *o = ps->o;
    double *dst[4];
    char buf[128];
    char *tok, *save = NULL;
    int k = 0;
    dst[0] = &o->dc_g;
    dst[1] = &o->dc_k;
    dst[2] = &o->dc_k_i;
    dst[3] = &o->dc_max_turn;
    if (strlen(s) >= sizeof buf) return fail(ps, "--dirctl: expected G,K,KI,MAXDEG, got '%s'", s);
    strcpy(buf, s);
    for (tok = strtok_r(buf, ",", &save); tok != NULL; tok = strtok_r(NULL, ",", &save)) {
        if (k >= 4) return fail(ps, "--dirctl: expected G,K,KI,MAXDEG, got '%s'", s);
        if (parse_num(ps, "--dirctl", tok, 0.0, 1e3, dst[k]) != SNAKE_OK) return SNAKE_E_RANGE;
        ++k;
    }
    if (k != 4) return fail(ps, "--dirctl: expected G,K,KI,MAXDEG, got '%s'", s);
    o->dc_max_turn *= DEG;
    return SNAKE_OK;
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
    o->k_theta = (sc == SNAKE_SC_CONCERTINA) ? 0.0 : 0.2;
    o->dir_mode = SNAKE_DIR_RELATIVE;
    o->start_mode = SNAKE_START_PAPER;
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
    o->field_length = 4.0;
    o->corridor_width = 0.55;
    o->link_radius = 0.03;
    o->mu_obstacle = 0.0;
    o->k_contact = 2.0e5;
    o->c_contact = 5.0;
    o->contact_noise = 0.0;
    o->contact_threshold = 0.5;
    o->sensor_range = 1.0;
    o->adapt_lead = 1.0e6;
    o->adapt_press = 0.01;
    o->adapt_behind = 0.0;
    o->adapt_support = 2;
    o->adapt_at = 0;
    o->adapt_adv_max = 1.0;
    o->adapt_lat_max = 0.8;
    o->adapt_slack = 0.04;
    o->adapt_fb = -0.5;
    o->adapt_fb_force = 20.0;
    o->adapt_fb_tau = 0.3;
    o->adapt_search = 1.0; /* off: the escape does better (docs/obstacles.md) */
    o->adapt_search_after = 3.0;
    o->adapt_escape = 30.0 * DEG;
    o->adapt_escape_delta = -40.0 * DEG;
    o->adapt_escape_blend = 0.5;
    o->adapt_escape_force = 5.0;
    o->adapt_escape_omega = 70.0 * DEG;
    o->adapt_escape_k = 0.5;
    o->adapt_escape_max_off = 30.0 * DEG;
    o->adapt_escape_tau = 3.0;
    if (sc == SNAKE_SC_PEG_FIELD || sc == SNAKE_SC_CORRIDOR) {
        /* 0.5 ms: a link wedged between two stiff pegs (kN) can outrun ode3
         * at 1 ms (make contact-study, docs/obstacles.md) */
        o->substeps = 2 * SNAKE_SIM_DEFAULT_SUBSTEPS;
    }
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

/* The numeric options: name, where the value goes, its range on the
 * command line, and a scale to the stored unit (DEG for angles). */
typedef struct {
    const char *name;
    size_t offset; /* of the double (or int) in snake_sim_opts_t */
    int is_int;
    double lo, hi, scale;
} num_opt_t;

#define D(name, field, lo, hi, scale)                             \
    {                                                             \
        name, offsetof(snake_sim_opts_t, field), 0, lo, hi, scale \
    }
#define I(name, field, lo, hi)                                  \
    {                                                           \
        name, offsetof(snake_sim_opts_t, field), 1, lo, hi, 1.0 \
    }
static const num_opt_t num_opts[] = {
    I("--links", links, 2, SNAKE_MAX_LINKS),
    D("--half-length", half_length, 1e-3, 10.0, 1.0),
    D("--mass", mass, 1e-3, 1e3, 1.0),
    D("--mu-t", mu_t, 0.0, 10.0, 1.0),
    D("--mu-n", mu_n, 0.0, 10.0, 1.0),
    D("--c-t", c_t, 0.0, 1e4, 1.0),
    D("--c-n", c_n, 0.0, 1e4, 1.0),
    D("--coulomb-eps", coulomb_eps, 0.0, 1.0, 1.0),
    D("--v-shape", v_shape, 0.0, 10.0, 1.0),
    D("--duration", duration, 0.0, 1e7, 1.0),
    D("--dt", dt, 1e-4, 1.0, 1.0),
    I("--substeps", substeps, 1, 10000),
    D("--k-theta", k_theta, 0.0, 10.0, 1.0),
    D("--kp", kp, 0.0, 1e4, 1.0),
    D("--kd", kd, 0.0, 1e4, 1.0),
    D("--u-max", u_max, 1e-6, 1e5, 1.0),
    D("--joint-limit", joint_limit, 0.1, 180.0, DEG),
    D("--serp-amp", serp_amp, 0.0, 90.0, DEG),
    D("--serp-omega", serp_omega, 0.0, 3600.0, DEG),
    D("--serp-delta", serp_delta, -180.0, 180.0, DEG),
    D("--serp-k-offset", serp_k_offset, 0.0, 10.0, 1.0),
    I("--roll-joint", roll_joint, 0, SNAKE_MAX_LINKS),
    D("--roll-s", roll_s, 0.0, 2.0, 1.0),
    I("--seed", seed, 0, 2147483647),
    D("--density", density, 0.0, 100.0, 1.0),
    D("--field-length", field_length, 0.1, 1000.0, 1.0),
    D("--corridor-width", corridor_width, 0.01, 100.0, 1.0),
    D("--link-radius", link_radius, 0.0, 1.0, 1.0),
    D("--mu-obstacle", mu_obstacle, 0.0, 10.0, 1.0),
    D("--contact-stiffness", k_contact, 1.0, 1e8, 1.0),
    D("--contact-damping", c_contact, 0.0, 1e3, 1.0),
    D("--contact-noise", contact_noise, 0.0, 1e4, 1.0),
    D("--contact-threshold", contact_threshold, 0.0, 1e4, 1.0),
    D("--sensor-range", sensor_range, 0.0, 100.0, 1.0),
    D("--adapt-lead", adapt_lead, 0.0, 1e6, 1.0),
    D("--adapt-press", adapt_press, 0.0, 0.1, 1.0),
    D("--adapt-behind", adapt_behind, 0.0, 100.0, 1.0),
    I("--adapt-support", adapt_support, 0, 1000),
    D("--adapt-adv-max", adapt_adv_max, 0.01, 100.0, 1.0),
    D("--adapt-lat-max", adapt_lat_max, 0.01, 100.0, 1.0),
    D("--adapt-slack", adapt_slack, 0.0, 0.1, 1.0),
    D("--adapt-fb", adapt_fb, -1.0, 1.0, 1.0),
    D("--adapt-fb-force", adapt_fb_force, 1e-3, 1e4, 1.0),
    D("--adapt-fb-tau", adapt_fb_tau, 0.0, 10.0, 1.0),
    D("--adapt-search", adapt_search, 1.0, 4.0, 1.0),
    D("--adapt-search-after", adapt_search_after, 0.0, 1e4, 1.0),
    D("--adapt-escape", adapt_escape, 0.0, 90.0, DEG),
    D("--adapt-escape-delta", adapt_escape_delta, -180.0, -0.01, DEG),
    D("--adapt-escape-blend", adapt_escape_blend, 0.01, 10.0, 1.0),
    D("--adapt-escape-force", adapt_escape_force, 0.0, 1e4, 1.0),
    D("--adapt-escape-omega", adapt_escape_omega, 0.01, 1000.0, DEG),
    D("--adapt-escape-k", adapt_escape_k, 0.0, 10.0, 1.0),
    D("--adapt-escape-max-off", adapt_escape_max_off, 0.0, 90.0, DEG),
    D("--adapt-escape-tau", adapt_escape_tau, 0.01, 100.0, 1.0),
    D("--imu-noise", imu_noise, 0.0, 90.0, DEG),
    D("--imu-bias", imu_bias, -180.0, 180.0, DEG),
    I("--imu-seed", imu_seed, 0, 2147483647),
    D("--bus-timeout", bus_timeout, 0.01, 3600.0, 1.0),
    D("--start-timeout", start_timeout, 10.0, 3600.0, 1.0),
    I("--t-hold", t_hold, 1, 1000),
    I("--t-limp", t_limp, 2, 60000),
    I("--stale-ticks", stale_ticks, 1, 254),
    D("--bus-loss", bus_loss, 0.0, 100.0, 0.01),
    D("--bus-latency-ms", bus_latency, 0.0, 10000.0, 0.001),
    I("--bus-seed", bus_seed, 0, 2147483647),
    D("--max-refused", max_refused, 0.0, 1.0, 1.0),
};
#undef D
#undef I

/* The options that take one of a few words. */
typedef struct {
    const char *name, *expect; /* expect: "coulomb or viscous" */
    size_t offset;             /* of the int in snake_sim_opts_t */
    const char *word[3];       /* NULL-terminated when fewer than 3 */
    int value[3];
} word_opt_t;

static const word_opt_t word_opts[] = {
    {"--friction",
     "coulomb or viscous",
     offsetof(snake_sim_opts_t, friction),
     {"coulomb", "viscous"},
     {SNAKE_FRICTION_COULOMB, SNAKE_FRICTION_VISCOUS}},
    {"--integrator",
     "ode3 or rk4",
     offsetof(snake_sim_opts_t, integrator),
     {"ode3", "rk4"},
     {SNAKE_INT_ODE3, SNAKE_INT_RK4}},
    {"--dir-mode",
     "relative, absolute or predictive",
     offsetof(snake_sim_opts_t, dir_mode),
     {"relative", "absolute", "predictive"},
     {SNAKE_DIR_RELATIVE, SNAKE_DIR_ABSOLUTE, SNAKE_DIR_PREDICTIVE}},
    {"--start",
     "paper or lead-in",
     offsetof(snake_sim_opts_t, start_mode),
     {"paper", "lead-in", NULL},
     {SNAKE_START_PAPER, SNAKE_START_LEAD_IN, 0}},
    {"--adapt", "on or off", offsetof(snake_sim_opts_t, adapt), {"on", "off"}, {1, 0}},
    {"--adapt-at",
     "flank or apex",
     offsetof(snake_sim_opts_t, adapt_at),
     {"flank", "apex"},
     {1, 0}},
    {"--prior",
     "sensor or none",
     offsetof(snake_sim_opts_t, prior),
     {"sensor", "none"},
     {SNAKE_SIM_PRIOR_SENSOR, SNAKE_SIM_PRIOR_NONE}},
};

#define COUNT(a) (sizeof(a) / sizeof((a)[0]))

/* 1 and *st set if a is a numeric option (v its value), else 0. */
static int try_num(parser_t *ps, const char *a, const char *v, snake_status_t *st)
{
    size_t i;
    for (i = 0; i < COUNT(num_opts); ++i) {
        const num_opt_t *n = &num_opts[i];
        char *field = (char *)ps->o + n->offset;
        if (strcmp(a, n->name) != 0) continue;
        if (n->is_int) {
            int iv = 0;
            *st = parse_int(ps, a, v, (int)n->lo, (int)n->hi, &iv);
            if (*st == SNAKE_OK) memcpy(field, &iv, sizeof iv);
        } else {
            double dv = 0.0;
            *st = parse_num(ps, a, v, n->lo, n->hi, &dv);
            dv *= n->scale;
            if (*st == SNAKE_OK) memcpy(field, &dv, sizeof dv);
        }
        return 1;
    }
    return 0;
}

/* 1 and *st set if a is a word option, else 0. */
static int try_word(parser_t *ps, const char *a, const char *v, snake_status_t *st)
{
    size_t i;
    int k;
    for (i = 0; i < COUNT(word_opts); ++i) {
        const word_opt_t *w = &word_opts[i];
        if (strcmp(a, w->name) != 0) continue;
        for (k = 0; k < 3 && w->word[k] != NULL; ++k) {
            if (strcmp(v, w->word[k]) == 0) {
                memcpy((char *)ps->o + w->offset, &w->value[k], sizeof(int));
                *st = SNAKE_OK;
                return 1;
            }
        }
        *st = fail(ps, "%s: expected %s, got '%s'", a, w->expect, v);
        return 1;
    }
    return 0;
}

/* 1 if a is an option that takes a value. */
static int takes_value(const char *a)
{
    static const char *const other[] = {
        "--scenario",    "--heading", "--csv",         "--curve-csv", "--can",
        "--can-base-id", "--dirctl",  "--obstacles",   "--gait",      "--obstacles-out",
        "--plant-can",   "--ctl-csv", "--bus-blackout"};
    size_t i;
    for (i = 0; i < COUNT(num_opts); ++i) {
        if (strcmp(a, num_opts[i].name) == 0) return 1;
    }
    for (i = 0; i < COUNT(word_opts); ++i) {
        if (strcmp(a, word_opts[i].name) == 0) return 1;
    }
    for (i = 0; i < COUNT(other); ++i) {
        if (strcmp(a, other[i]) == 0) return 1;
    }
    return 0;
}

/* One option a that takes a value v (takes_value(a) is 1). */
static snake_status_t parse_valued(parser_t *ps, const char *a, const char *v)
{
    snake_sim_opts_t *o = ps->o;
    snake_status_t st = SNAKE_OK;
    int base = 0;
    if (try_num(ps, a, v, &st) || try_word(ps, a, v, &st)) return st;
    if (strcmp(a, "--heading") == 0) return parse_sched(ps, v);
    if ((strcmp(a, "--csv") == 0 || strcmp(a, "--curve-csv") == 0 || strcmp(a, "--can") == 0) &&
        v[0] == '\0') {
        return fail(ps, "%s: empty %s", a,
                    strcmp(a, "--can") == 0 ? "interface name" : "file name");
    }
    if (strcmp(a, "--dirctl") == 0) return parse_dirctl(ps, v);
    if (strcmp(a, "--csv") == 0)
        o->csv = v;
    else if (strcmp(a, "--curve-csv") == 0)
        o->curve_csv = v;
    else if (strcmp(a, "--can") == 0)
        o->can_iface = v;
    else if (strcmp(a, "--obstacles") == 0)
        o->obstacles = v;
    else if (strcmp(a, "--obstacles-out") == 0)
        o->obstacles_out = v;
    else if (strcmp(a, "--gait") == 0) {
        if (strcmp(v, "lu") == 0)
            o->gait = SNAKE_SC_UNDULATION;
        else if (strcmp(v, "concertina") == 0)
            o->gait = SNAKE_SC_CONCERTINA;
        else if (strcmp(v, "serpenoid") == 0)
            o->gait = SNAKE_SC_SERPENOID;
        else
            st = fail(ps, "--gait: expected lu, concertina or serpenoid, got '%s'", v);
    } else if (strcmp(a, "--plant-can") == 0)
        o->plant_can = v;
    else if (strcmp(a, "--ctl-csv") == 0)
        o->ctl_csv = v;
    else if (strcmp(a, "--bus-blackout") == 0) {
        char b[64], *c;
        if (strlen(v) >= sizeof b || (c = strchr(strcpy(b, v), ':')) == NULL) {
            return fail(ps, "--bus-blackout: expected T:LEN in s, got '%s'", v);
        }
        *c = '\0';
        if (parse_num(ps, "--bus-blackout (start)", b, 0.0, 1e7, &o->blackout_t) != SNAKE_OK ||
            parse_num(ps, "--bus-blackout (length)", c + 1, 0.0, 1e7, &o->blackout_len) !=
                SNAKE_OK) {
            return SNAKE_E_RANGE;
        }
    } else if (strcmp(a, "--can-base-id") == 0) {
        st = parse_int_base(ps, a, v, 0, (int)SNAKE_CAN_MAX_BASE_ID, 1, &base);
        o->can_base = (unsigned)base;
    } /* --scenario: read first, by find_scenario */
    return st;
}

/* 1 if s reads as an option, so it is not taken as a value. */
static int looks_like_option(const char *s)
{
    return strncmp(s, "--", 2) == 0 || strcmp(s, "-h") == 0;
}

/* The scenario sets the defaults, so it is found first; --help too (as an
 * argument of its own: the value of an option is skipped). */
static snake_status_t find_scenario(parser_t *ps, int argc, char **argv, int *sc)
{
    int i, k;
    *sc = SNAKE_SC_UNDULATION;
    for (i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) {
            ps->o->help = 1;
            return SNAKE_OK;
        }
        if (takes_value(argv[i]) && strcmp(argv[i], "--scenario") != 0) {
            ++i; /* its value, even "--help" (refused later) */
            continue;
        }
        if (strcmp(argv[i], "--scenario") == 0) {
            if (i + 1 >= argc) return fail(ps, "--scenario needs a value");
            if (looks_like_option(argv[i + 1])) {
                return fail(ps, "--scenario needs a value, got the option '%s'", argv[i + 1]);
            }
            for (k = 0, *sc = -1; k < SNAKE_SC_COUNT; ++k) {
                if (strcmp(argv[i + 1], scenario_names[k]) == 0) *sc = k;
            }
            if (*sc < 0) {
                return fail(ps,
                            "unknown scenario '%s'; choose lateral-undulation, concertina, "
                            "lateral-rolling, serpenoid, peg-field or corridor",
                            argv[i + 1]);
            }
        }
    }
    return SNAKE_OK;
}

/* Control characters in a message (from an echoed argument) become '?':
 * the message stays one line. */
static void one_line(char *s)
{
    for (; *s != '\0'; ++s) {
        if ((unsigned char)*s < 0x20u || *s == 0x7f) *s = '?';
    }
}

/* Checks across options, after all are read. */
/* The closed loop's options (docs/bus.md). */
static snake_status_t check_bus(parser_t *ps)
{
    snake_sim_opts_t *o = ps->o;
    if (o->lockstep && o->realtime) return fail(ps, "--lockstep and --realtime exclude each other");
    if (o->plant_can != NULL && !o->realtime) o->lockstep = 1; /* the default over the bus */
    if (o->t_limp <= o->t_hold) return fail(ps, "--t-limp must be above --t-hold");
    if (!o->bus_quantize && (o->bus_loss > 0.0 || o->bus_latency > 0.0 || o->blackout_len > 0.0)) {
        return fail(ps, "--bus-loss, --bus-latency-ms and --bus-blackout need --bus-quantize");
    }
    if (o->plant_can != NULL && (o->bus_quantize || o->can_iface != NULL)) {
        return fail(ps, "--plant-can excludes --bus-quantize and --can");
    }
    if ((o->plant_can != NULL || o->bus_quantize) &&
        (o->scenario == SNAKE_SC_PEG_FIELD || o->scenario == SNAKE_SC_CORRIDOR ||
         o->obstacles != NULL)) {
        return fail(ps,
                    "obstacles are not on the closed-loop bus yet (--plant-can, --bus-quantize)");
    }
    if ((o->plant_can != NULL || o->bus_quantize || o->can_iface != NULL) &&
        !(o->dt * 1e6 + 0.5 < 65536.0)) { /* found by fuzz_snakesim_args */
        return fail(ps, "--dt: at most 0.065535 s on a CAN bus (the STATUS frame carries the "
                        "period in 16 bits of microseconds)");
    }
    if ((o->plant_can != NULL || o->bus_quantize) && o->can_base > SNAKE_CAN_BUS_MAX_BASE_ID) {
        return fail(ps, "--can-base-id: at most 0x%X on the closed-loop bus",
                    (unsigned)SNAKE_CAN_BUS_MAX_BASE_ID);
    }
    return SNAKE_OK;
}

static snake_status_t check_all(parser_t *ps)
{
    snake_sim_opts_t *o = ps->o;
    if (o->csv != NULL && o->curve_csv != NULL && strcmp(o->csv, o->curve_csv) == 0) {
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
    if (o->scenario == SNAKE_SC_ROLLING) {
        if (o->roll_joint < 0) o->roll_joint = o->links / 2; /* the middle joint (5 of 10) */
        if (o->roll_joint > o->links) return fail(ps, "--roll-joint: must be at most --links");
    }
    return check_bus(ps);
}

static snake_status_t parse_args(parser_t *ps, int argc, char **argv);

snake_status_t snake_sim_opts_parse(snake_sim_opts_t *o, int argc, char **argv, char *err,
                                    size_t errlen)
{
    parser_t ps;
    snake_status_t st;
    if (o == NULL || argv == NULL || err == NULL || errlen == 0u) return SNAKE_E_NULL;
    ps.o = o;
    ps.err = err;
    ps.errlen = errlen;
    err[0] = '\0';
    st = parse_args(&ps, argc, argv);
    if (st != SNAKE_OK) one_line(err);
    return st;
}

static snake_status_t parse_args(parser_t *ps, int argc, char **argv)
{
    snake_sim_opts_t *o = ps->o;
    snake_status_t st;
    int i, sc;
    o->help = 0;
    st = find_scenario(ps, argc, argv, &sc);
    if (st != SNAKE_OK || o->help) return st;
    (void)snake_sim_opts_default(o, (snake_sim_scenario_t)sc);
    for (i = 1; i < argc; ++i) {
        const char *a = argv[i];
        if (strcmp(a, "--realtime") == 0) {
            o->realtime = 1;
            continue;
        }
        if (strcmp(a, "--quiet") == 0) {
            o->quiet = 1;
            continue;
        }
        if (strcmp(a, "--contact-log") == 0) {
            o->contact_log = 1;
            continue;
        }
        if (strcmp(a, "--csv-torques") == 0) {
            o->csv_torques = 1;
            continue;
        }
        if (strcmp(a, "--lockstep") == 0) {
            o->lockstep = 1;
            continue;
        }
        if (strcmp(a, "--bus-quantize") == 0) {
            o->bus_quantize = 1;
            continue;
        }
        if (strcmp(a, "--can-fd") == 0) {
            o->can_fd = 1;
            continue;
        }
        if (!takes_value(a)) return fail(ps, "unknown option '%s'", a);
        if (i + 1 >= argc) return fail(ps, "%s needs a value", a);
        if (looks_like_option(argv[i + 1])) {
            return fail(ps, "%s needs a value, got the option '%s'", a, argv[i + 1]);
        }
        st = parse_valued(ps, a, argv[i + 1]);
        if (st != SNAKE_OK) return st;
        ++i;
    }
    return check_all(ps);
}
