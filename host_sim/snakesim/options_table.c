/* SPDX-License-Identifier: MIT
 * options_table.c - snakesim's options as data (options.h, opt_table.h):
 * one row per option in one array per group, the group titles and the
 * phrases of the context bits, and snakesim's table. snakectl's table
 * reuses snake_sim_shared_blocks. The
 * custom values are options_values.c's.
 */
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "integrator.h"
#include "model.h"
#include "options.h"
#include "options_values.h"
#include "snake/can_bus.h"
#include "snake/can_msg.h"
#include "snake/config.h"
#include "snake/motion.h"

#define DEG      SNAKE_SIM_DEG
#define F(field) offsetof(snake_sim_opts_t, field)
#define SC(s)    (1u << (s))

enum { G_SCENARIO, G_ROBOT, G_SIM, G_CTRL, G_OBST, G_ADAPT, G_OUT, G_BUS, G_COUNT };

const char *const snake_sim_groups[SNAKE_SIM_N_GROUPS] = {
    "scenario",
    "robot and ground",
    "simulation",
    "controller",
    "obstacles (docs/obstacles.md)",
    "adaptive generator (--adapt on; docs/obstacles.md)",
    "output",
    "closed loop over the bus (docs/bus.md)"};
/* G_COUNT == SNAKE_SIM_N_GROUPS, G_BUS == SNAKE_SIM_GROUP_BUS: a negative size otherwise */
typedef char groups_match[(G_COUNT == SNAKE_SIM_N_GROUPS && G_BUS == SNAKE_SIM_GROUP_BUS) ? 1 : -1];

const char *const snake_sim_where_names[SNAKE_SIM_AT_COUNT] = {
    "--scenario lateral-undulation",
    "--scenario concertina",
    "--scenario lateral-rolling",
    "--scenario serpenoid",
    "--scenario peg-field",
    "--scenario corridor",
    "lateral-undulation or concertina (or --gait lu|concertina)",
    "the serpenoid (or --gait serpenoid)",
    "--scenario lateral-rolling",
    "--dir-mode predictive",
    "--scenario peg-field or corridor",
    "--adapt on",
    "--adapt on --prior sensor",
    "obstacles (peg-field, corridor or --obstacles)",
    "--seed",
    "--friction coulomb",
    "--friction viscous",
    "--csv",
    "a shape curve (not the serpenoid or the reflex, not on the bus)",
    "a run off the bus",
    "a CAN bus (--can, --plant-can or --bus-quantize)",
    "--plant-can or --bus-quantize",
    "--plant-can",
    "--plant-can or --bus-quantize",
    "--bus-quantize",
    "--bus-quantize",
    "the controller in this process (not with --plant-can)",
    "--pose-log",
    "--gait reflex"};

static const opt_word_t w_friction[] = {
    {"coulomb", SNAKE_FRICTION_COULOMB}, {"viscous", SNAKE_FRICTION_VISCOUS}, {NULL, 0}};
static const opt_word_t w_integrator[] = {
    {"ode3", SNAKE_INT_ODE3}, {"rk4", SNAKE_INT_RK4}, {NULL, 0}};
static const opt_word_t w_step[] = {{"adaptive", 0}, {"fixed", 1}, {NULL, 0}};
static const opt_word_t w_dir_mode[] = {{"relative", SNAKE_DIR_RELATIVE},
                                        {"absolute", SNAKE_DIR_ABSOLUTE},
                                        {"predictive", SNAKE_DIR_PREDICTIVE},
                                        {NULL, 0}};
static const opt_word_t w_start[] = {
    {"paper", SNAKE_START_PAPER}, {"lead-in", SNAKE_START_LEAD_IN}, {NULL, 0}};
static const opt_word_t w_gait[] = {{"lu", SNAKE_SC_UNDULATION},
                                    {"concertina", SNAKE_SC_CONCERTINA},
                                    {"serpenoid", SNAKE_SC_SERPENOID},
                                    {"reflex", SNAKE_SIM_GAIT_REFLEX},
                                    {NULL, 0}};
static const opt_word_t w_field_gen[] = {
    {"darts", SNAKE_SIM_FIELD_DARTS}, {"clustered", SNAKE_SIM_FIELD_CLUSTERED}, {NULL, 0}};
static const opt_word_t w_onoff[] = {{"on", 1}, {"off", 0}, {NULL, 0}};
static const opt_word_t w_at[] = {{"apex", 0}, {"flank", 1}, {NULL, 0}};
static const opt_word_t w_prior[] = {
    {"sensor", SNAKE_SIM_PRIOR_SENSOR}, {"none", SNAKE_SIM_PRIOR_NONE}, {NULL, 0}};

#define NUM(n, a, f, l, h, s, g, w, txt)                                                    \
    {                                                                                       \
        .name = n, .kind = OPT_NUM, .arg = a, .lo = l, .hi = h, .scale = s, .offset = F(f), \
        .group = g, .where = w, .help = txt                                                 \
    }
#define INT(n, a, f, l, h, g, w, txt)                                                       \
    {                                                                                       \
        .name = n, .kind = OPT_INT, .arg = a, .lo = l, .hi = h, .offset = F(f), .group = g, \
        .where = w, .help = txt                                                             \
    }
#define WORD(n, f, ws, g, w, txt)                                                         \
    {                                                                                     \
        .name = n, .kind = OPT_WORD, .words = ws, .offset = F(f), .group = g, .where = w, \
        .help = txt                                                                       \
    }
#define FLAG(n, f, g, w, txt)                                                            \
    {                                                                                    \
        .name = n, .kind = OPT_FLAG, .offset = F(f), .group = g, .where = w, .help = txt \
    }
#define NAME(n, k, a, f, g, w, txt)                                                         \
    {                                                                                       \
        .name = n, .kind = k, .arg = a, .offset = F(f), .group = g, .where = w, .help = txt \
    }

#define AT_OBST   SNAKE_SIM_AT_OBST
#define AT_ADAPT  SNAKE_SIM_AT_ADAPT
#define AT_PLANT  SNAKE_SIM_AT_PLANT
#define AT_QUANT  SNAKE_SIM_AT_QUANT
#define AT_SOCKET SNAKE_SIM_AT_SOCKET
#define AT_POSE   SNAKE_SIM_AT_POSE
#define AT_REFLEX SNAKE_SIM_AT_REFLEX

/* The rows, one array per group (named after it; G_CTRL, G_OBST and
 * G_ADAPT in a few), in --help order within the group. snakectl shares the
 * *_shared arrays (the scenario, the controller, the bus); the *_own ones
 * are snakesim's alone. --list-options prints the arrays in the order of
 * SHARED_BLOCKS, OWN_BLOCKS below (ctrl_reflex between G_OBST's two keeps
 * its order). An array left out of the blocks is an unused variable (an
 * error with -Werror); tests/host_sim/test_snakesim.c checks the joined
 * table (opt_check_table: no name twice, no block empty, every group). */

/* G_SCENARIO */
static const opt_row_t scenario_shared[] = {
    {.name = "--scenario",
     .kind = OPT_CUSTOM,
     .arg = "NAME",
     .parse = snake_sim_parse_scenario,
     .show = snake_sim_show_scenario,
     .deflt = "lateral-undulation",
     .early = 1,
     .group = G_SCENARIO,
     .help = "lateral-undulation (Fig. 7), concertina (Fig. 8), lateral-rolling (Fig. 9, "
             "planar), serpenoid (the sinusoidal baseline), peg-field (pegs ahead, isotropic "
             "ground) or corridor (two walls); it sets the other defaults"},
};

/* G_ROBOT */
static const opt_row_t robot_shared[] = {
    INT("--links", "N", links, 2, SNAKE_MAX_LINKS, G_ROBOT, 0u, "links"),
    NUM("--half-length", "M", half_length, 1e-3, 10.0, 1.0, G_ROBOT, 0u,
        "half link length l in m (links are 2 l long)"),
};

/* G_SIM */
static const opt_row_t sim_shared[] = {
    NUM("--duration", "S", duration, 0.0, 1e7, 1.0, G_SIM, 0u, "simulated time"),
    NUM("--dt", "S", dt, 1e-4, 1.0, 1.0, G_SIM, 0u, "control period"),
};

/* G_CTRL */
static const opt_row_t ctrl_shared[] = {
    NUM("--v-shape", "M/S", v_shape, 0.0, 10.0, 1.0, G_CTRL, SNAKE_SIM_AT_MG,
        "head speed along the shape curve"),
    NUM("--k-theta", "K", k_theta, 0.0, 10.0, 1.0, G_CTRL, SNAKE_SIM_AT_MG,
        "directional controller gain (18)"),
    WORD("--dir-mode", dir_mode, w_dir_mode, G_CTRL, SNAKE_SIM_AT_MG | SNAKE_SIM_AT_CTLNODE,
         "directional controller: the two readings of (18), or the predictive one of "
         "docs/directional-control.md"),
    {.name = "--dirctl",
     .kind = OPT_CUSTOM,
     .arg = "G,K,KI,MAXDEG",
     .parse = snake_sim_parse_dirctl,
     .show = snake_sim_show_dirctl,
     .group = G_CTRL,
     .where = SNAKE_SIM_AT_PRED,
     .help = "predictive controller: turn gain model G in [0.1, 2], loop gain K in (0, 2], "
             "integral gain KI in [0, 1], largest frame turn per SCP MAXDEG in (0, 90] degrees"},
    WORD("--start", start_mode, w_start, G_CTRL, SNAKE_SIM_AT_MG,
         "curve start: the paper's (body outside the curve) or a straight lead-in, body on "
         "the curve, entering (16) with half its first half-wave"),
    {.name = "--heading",
     .kind = OPT_CUSTOM,
     .arg = "T:DEG[,T:DEG...]",
     .parse = snake_sim_parse_sched,
     .show = snake_sim_show_sched,
     .group = G_CTRL,
     .help = "heading reference schedule: from time T (s) on, DEG degrees; at most 16 points"},
    NUM("--joint-limit", "DEG", joint_limit, 0.1, 180.0, DEG, G_CTRL, 0u, "joint reference limit"),
    NUM("--serp-amp", "DEG", serp_amp, 0.0, 90.0, DEG, G_CTRL, SNAKE_SIM_AT_SERP,
        "serpenoid amplitude"),
    NUM("--serp-omega", "DEG/S", serp_omega, 0.0, 3600.0, DEG, G_CTRL, SNAKE_SIM_AT_SERP,
        "serpenoid frequency"),
    NUM("--serp-delta", "DEG", serp_delta, -180.0, 180.0, DEG, G_CTRL, SNAKE_SIM_AT_SERP,
        "serpenoid phase shift between joints"),
    NUM("--serp-k-offset", "K", serp_k_offset, 0.0, 10.0, 1.0, G_CTRL, SNAKE_SIM_AT_SERP,
        "serpenoid heading gain: offset -K (theta_ref - theta_bar)"),
    {.name = "--roll-joint",
     .kind = OPT_INT,
     .arg = "J",
     .lo = 0,
     .hi = SNAKE_MAX_LINKS,
     .offset = F(roll_joint),
     .deflt = "N/2",
     .group = G_CTRL,
     .where = SNAKE_SIM_AT_ROLL,
     .help = "lateral rolling: the fixed joint, at most --links"},
    NUM("--roll-s", "S", roll_s, 0.0, 2.0, 1.0, G_CTRL, SNAKE_SIM_AT_ROLL,
        "lateral rolling: the curve parameter of the fixed joint"),
};

/* G_OUT */
static const opt_row_t out_shared[] = {
    {.name = "--can-base-id",
     .kind = OPT_INT,
     .arg = "ID",
     .lo = 0,
     .hi = SNAKE_CAN_MAX_BASE_ID,
     .hex = 1,
     .offset = F(can_base),
     .group = G_OUT,
     .where = SNAKE_SIM_AT_CAN,
     .help = "CAN base identifier, decimal or 0x hex"},
    FLAG("--realtime", realtime, G_OUT, 0u,
         "pace the control ticks at wall-clock rate (on the bus: instead of lockstep)"),
    FLAG("--quiet", quiet, G_OUT, 0u, "no summary on stderr (errors are still printed)"),
};

/* G_BUS */
static const opt_row_t bus_shared[] = {
    {.name = "--lockstep",
     .kind = OPT_FLAG,
     .offset = F(lockstep),
     .deflt = "on over SocketCAN unless --realtime",
     .group = G_BUS,
     .where = AT_SOCKET,
     .help = "advance a tick only when the other side's frames of that tick arrived"},
    FLAG("--can-fd", can_fd, G_BUS, SNAKE_SIM_AT_BUS,
         "references as CAN FD frames (interface MTU 72)"),
    NUM("--bus-timeout", "S", bus_timeout, 0.01, 3600.0, 1.0, G_BUS, AT_SOCKET,
        "lockstep: the longest wait for a tick's frames"),
    NUM("--start-timeout", "S", start_timeout, 10.0, 3600.0, 1.0, G_BUS, AT_SOCKET,
        "the longest wait for the other side at the start"),
    INT("--stale-ticks", "T", stale_ticks, 1, 254, G_BUS, SNAKE_SIM_AT_CTLNODE,
        "controller node: feedback or IMU stale after T ticks"),
};

/* G_ROBOT */
static const opt_row_t robot_own[] = {
    NUM("--mass", "KG", mass, 1e-3, 1e3, 1.0, G_ROBOT, 0u, "link mass"),
    WORD("--friction", friction, w_friction, G_ROBOT, 0u,
         "ground friction law (model.h): Coulomb with mu, or viscous with c"),
    NUM("--mu-t", "X", mu_t, 0.0, 10.0, 1.0, G_ROBOT, SNAKE_SIM_AT_COULOMB,
        "Coulomb coefficient along a link"),
    NUM("--mu-n", "X", mu_n, 0.0, 10.0, 1.0, G_ROBOT, SNAKE_SIM_AT_COULOMB,
        "Coulomb coefficient across a link"),
    NUM("--c-t", "X", c_t, 0.0, 1e4, 1.0, G_ROBOT, SNAKE_SIM_AT_VISCOUS,
        "viscous coefficient along a link, N s/m"),
    NUM("--c-n", "X", c_n, 0.0, 1e4, 1.0, G_ROBOT, SNAKE_SIM_AT_VISCOUS,
        "viscous coefficient across a link, N s/m"),
    NUM("--coulomb-eps", "V", coulomb_eps, 0.0, 1.0, 1.0, G_ROBOT, SNAKE_SIM_AT_COULOMB,
        "sgn regularisation in m/s"),
};

/* G_SIM */
static const opt_row_t sim_own[] = {
    INT("--substeps", "K", substeps, 1, 10000, G_SIM, 0u, "physics steps per control period"),
    WORD("--integrator", integrator, w_integrator, G_SIM, 0u, "the physics integrator"),
    WORD("--step", step_fixed, w_step, G_SIM, SNAKE_SIM_AT_OBST,
         "the physics step with obstacles: error controlled, at most dt/K (adaptive), or K fixed "
         "steps (fixed)"),
    NUM("--step-tol", "X", step_tol, 1e-9, 1.0, 1.0, G_SIM, SNAKE_SIM_AT_OBST,
        "--step adaptive: the error tolerance (docs/obstacles.md)"),
    NUM("--step-min", "S", step_min, 1e-12, 1.0, 1.0, G_SIM, SNAKE_SIM_AT_OBST,
        "--step adaptive: the floor of the step; below it the run stops (exit 3)"),
};

/* G_CTRL: the joint controller */
static const opt_row_t ctrl_own[] = {
    NUM("--kp", "X", kp, 0.0, 1e4, 1.0, G_CTRL, 0u, "joint controller (15): proportional gain"),
    NUM("--kd", "X", kd, 0.0, 1e4, 1.0, G_CTRL, 0u, "joint controller (15): derivative gain"),
    NUM("--u-max", "NM", u_max, 1e-6, 1e5, 1.0, G_CTRL, 0u, "joint torque limit"),
};

/* G_OBST: where the obstacles come from, and the gait among them */
static const opt_row_t obst_own[] = {
    NAME("--obstacles", OPT_FILE, "FILE", obstacles, G_OBST, 0u,
         "pegs 'x,y,r' (after a header line x,y,r) and walls 'x0,y0,x1,y1,r' (after a header "
         "line x0,y0,x1,y1,r), metres; any scenario"),
    {.name = "--seed",
     .kind = OPT_INT,
     .arg = "S",
     .lo = 0,
     .hi = 2147483647,
     .offset = F(seed),
     .deflt = "none: the regular lattice",
     .group = G_OBST,
     .where = SC(SNAKE_SC_PEG_FIELD),
     .help = "a random field of non-overlapping pegs from seed S"},
    NUM("--density", "D", density, 0.0, 100.0, 1.0, G_OBST, SNAKE_SIM_AT_SEED,
        "the random field's pegs per m^2"),
    WORD("--field-gen", field_gen, w_field_gen, G_OBST, SNAKE_SIM_AT_SEED,
         "the random field's generator: darts (radii 3-7 cm, gaps >= 2 cm, uniform) or "
         "clustered (radii 3.5-6.5 cm, gaps >= 3 cm, in clusters; docs/obstacles.md)"),
    NUM("--field-length", "M", field_length, 0.1, 1000.0, 1.0, G_OBST, SC(SNAKE_SC_PEG_FIELD),
        "how far past the head the pegs go"),
    NUM("--corridor-width", "M", corridor_width, 0.01, 100.0, 1.0, G_OBST, SC(SNAKE_SC_CORRIDOR),
        "between the wall surfaces"),
    WORD("--gait", gait, w_gait, G_OBST, SNAKE_SIM_AT_GAIT,
         "the controller among the obstacles (reflex: the decentralized contact reflex, "
         "docs/reflex.md)"),
};

/* G_CTRL: the contact reflex (--gait reflex) */
static const opt_row_t ctrl_reflex[] = {
    NUM("--reflex-amp", "DEG", reflex_amp, 0.0, 90.0, DEG, G_CTRL, AT_REFLEX,
        "contact reflex: the head's curvature wave amplitude (at most --joint-limit)"),
    NUM("--reflex-omega", "DEG/S", reflex_omega, 0.0, 5729.0, DEG, G_CTRL, AT_REFLEX,
        "contact reflex: the head's wave frequency"),
    NUM("--reflex-v", "M/S", reflex_v, 0.01, 10.0, 1.0, G_CTRL, AT_REFLEX,
        "contact reflex: the speed the curvature travels tail-ward along the body"),
    NUM("--reflex-follow", "F", reflex_follow, 0.0, 1.0, 1.0, G_CTRL, AT_REFLEX,
        "contact reflex: what travels, 0 the references .. 1 the measured joint angles"),
    NUM("--reflex-gain", "RAD", reflex_gain, -1.0, 1.0, 1.0, G_CTRL, AT_REFLEX,
        "contact reflex: bend at full force (> 0 round the obstacle, < 0 away, 0 off)"),
    NUM("--reflex-force", "N", reflex_force, 1e-3, 1e4, 1.0, G_CTRL, AT_REFLEX,
        "contact reflex: the force of the full bend"),
    NUM("--reflex-tau", "S", reflex_tau, 0.0, 10.0, 1.0, G_CTRL, AT_REFLEX,
        "contact reflex: the bend's low-pass time constant"),
    NUM("--reflex-k", "K", reflex_k, 0.0, 10.0, 1.0, G_CTRL, AT_REFLEX,
        "contact reflex: heading gain, head curvature offset -K (theta_ref - theta_bar)"),
    NUM("--reflex-max-offset", "DEG", reflex_max_offset, 0.0, 90.0, DEG, G_CTRL, AT_REFLEX,
        "contact reflex: the largest heading offset"),
};

/* G_OBST: the contacts */
static const opt_row_t obst_contact[] = {
    NUM("--link-radius", "M", link_radius, 0.0, 1.0, 1.0, G_OBST, AT_OBST | AT_ADAPT,
        "capsule radius of the links"),
    NUM("--mu-obstacle", "X", mu_obstacle, 0.0, 10.0, 1.0, G_OBST, AT_OBST,
        "Coulomb friction at the obstacles"),
    NUM("--contact-stiffness", "K", k_contact, 1.0, 1e8, 1.0, G_OBST, AT_OBST,
        "Hunt-Crossley contact stiffness, N/m"),
    NUM("--contact-damping", "C", c_contact, 0.0, 1e3, 1.0, G_OBST, AT_OBST,
        "Hunt-Crossley contact damping, s/m"),
    NUM("--contact-noise", "N", contact_noise, 0.0, 1e4, 1.0, G_OBST, AT_OBST,
        "contact sensing: the noise on the force (sigma, N)"),
    NUM("--contact-threshold", "N", contact_threshold, 0.0, 1e4, 1.0, G_OBST, AT_OBST,
        "contact sensing: a contact counts above this force"),
    FLAG("--contact-log", contact_log, G_OBST, SNAKE_SIM_AT_LOCAL,
         "the contact and energy columns even without obstacles"),
    NAME("--obstacles-out", OPT_FILE, "FILE", obstacles_out, G_OBST, 0u,
         "write the run's obstacles (the --obstacles format)"),
};

/* G_ADAPT: the generator */
static const opt_row_t adapt_own[] = {
    WORD("--adapt", adapt, w_onoff, G_ADAPT, SNAKE_SIM_AT_CTRL,
         "the environment-adaptive generator (needs the lateral-undulation gait)"),
    WORD("--prior", prior, w_prior, G_ADAPT, AT_ADAPT,
         "what it knows besides its contacts: the forward range sensor, or nothing"),
    NUM("--sensor-range", "M", sensor_range, 0.0, 100.0, 1.0, G_ADAPT, SNAKE_SIM_AT_SENSOR,
        "the range sensor's reach from the head"),
    WORD("--adapt-at", adapt_at, w_at, G_ADAPT, AT_ADAPT,
         "obstacles at the apexes or at the crossings (flank)"),
    NUM("--adapt-lead", "M", adapt_lead, 0.0, 1e6, 1.0, G_ADAPT, AT_ADAPT,
        "registration: the largest lead of the head (1e6: off)"),
    NUM("--adapt-press", "M", adapt_press, 0.0, 0.1, 1.0, G_ADAPT, AT_ADAPT,
        "how far an apex presses into its obstacle"),
    NUM("--adapt-behind", "M", adapt_behind, 0.0, 100.0, 1.0, G_ADAPT, AT_ADAPT,
        "obstacles this far behind the head still count"),
    INT("--adapt-support", "K", adapt_support, 0, 1000, G_ADAPT, AT_ADAPT,
        "contacts needed before an obstacle is used"),
    NUM("--adapt-adv-max", "M", adapt_adv_max, 0.01, 100.0, 1.0, G_ADAPT, AT_ADAPT,
        "window: the farthest apex ahead"),
    NUM("--adapt-lat-max", "M", adapt_lat_max, 0.01, 100.0, 1.0, G_ADAPT, AT_ADAPT,
        "window: the farthest apex across"),
    NUM("--adapt-slack", "M", adapt_slack, 0.0, 0.1, 1.0, G_ADAPT, AT_ADAPT,
        "path check: the clearance given up"),
    NUM("--adapt-fb", "RAD", adapt_fb, -1.0, 1.0, 1.0, G_ADAPT, AT_ADAPT,
        "contact feedback gain (0: off)"),
    NUM("--adapt-fb-force", "N", adapt_fb_force, 1e-3, 1e4, 1.0, G_ADAPT, AT_ADAPT,
        "contact feedback: saturation force"),
    NUM("--adapt-fb-tau", "S", adapt_fb_tau, 0.0, 10.0, 1.0, G_ADAPT, AT_ADAPT,
        "contact feedback: low-pass time constant"),
    NUM("--adapt-search", "K", adapt_search, 1.0, 4.0, 1.0, G_ADAPT, AT_ADAPT,
        "search: the gait's steps times K after a quiet time (1: off)"),
    NUM("--adapt-search-after", "S", adapt_search_after, 0.0, 1e4, 1.0, G_ADAPT, AT_ADAPT,
        "the quiet time without contact of the search and the escape"),
};

/* G_ADAPT: the escape gait */
static const opt_row_t adapt_escape[] = {
    NUM("--adapt-escape", "DEG", adapt_escape, 0.0, 90.0, DEG, G_ADAPT, AT_ADAPT,
        "escape: the serpenoid's amplitude (0: off)"),
    NUM("--adapt-escape-delta", "DEG", adapt_escape_delta, -180.0, -0.01, DEG, G_ADAPT, AT_ADAPT,
        "escape: the serpenoid's phase shift (< 0)"),
    NUM("--adapt-escape-blend", "S", adapt_escape_blend, 0.01, 10.0, 1.0, G_ADAPT, AT_ADAPT,
        "escape: the cross-fade time"),
    NUM("--adapt-escape-force", "N", adapt_escape_force, 0.0, 1e4, 1.0, G_ADAPT, AT_ADAPT,
        "escape also while the low-passed contact force is below this (0: only after the "
        "quiet time)"),
    NUM("--adapt-escape-omega", "DEG/S", adapt_escape_omega, 0.01, 1000.0, DEG, G_ADAPT, AT_ADAPT,
        "escape: the serpenoid's frequency"),
    NUM("--adapt-escape-k", "K", adapt_escape_k, 0.0, 10.0, 1.0, G_ADAPT, AT_ADAPT,
        "escape: the serpenoid's heading gain"),
    NUM("--adapt-escape-max-off", "DEG", adapt_escape_max_off, 0.0, 90.0, DEG, G_ADAPT, AT_ADAPT,
        "escape: the largest heading offset"),
    NUM("--adapt-escape-tau", "S", adapt_escape_tau, 0.01, 100.0, 1.0, G_ADAPT, AT_ADAPT,
        "escape: the contact force's low-pass time constant"),
};

/* G_ADAPT: the real body and the jams */
static const opt_row_t adapt_body[] = {
    WORD("--adapt-body", adapt_body, w_onoff, G_ADAPT, AT_ADAPT,
         "contacts, range readings and the curve through the estimated real body "
         "(envmap.h section 6), or through the virtual snake"),
    NUM("--adapt-body-tau", "S", adapt_body_tau, 0.0, 100.0, 1.0, G_ADAPT, AT_ADAPT,
        "real body: the registration's low-pass time constant"),
    NUM("--adapt-jam", "S", adapt_jam, 0.0, 1e4, 1.0, G_ADAPT, AT_ADAPT,
        "jams: the time without progress of the estimate that is a jam (0: off)"),
    NUM("--adapt-jam-dist", "M", adapt_jam_dist, 1e-3, 100.0, 1.0, G_ADAPT, AT_ADAPT,
        "jams: the estimate's movement that is progress"),
    NUM("--adapt-jam-force", "N", adapt_jam_force, 0.0, 1e5, 1.0, G_ADAPT, AT_ADAPT,
        "jams: the low-passed contact force at least"),
    NUM("--adapt-jam-back", "M", adapt_jam_back, 0.0, 10.0, 1.0, G_ADAPT, AT_ADAPT,
        "jams: how far the head is moved back along the curve"),
    NUM("--adapt-jam-hold", "S", adapt_jam_hold, 0.0, 1e4, 1.0, G_ADAPT, AT_ADAPT,
        "jams: how long the escape gait is faded in"),
    NUM("--adapt-jam-rate", "M/S", adapt_jam_rate, 0.0, 100.0, 1.0, G_ADAPT, AT_ADAPT,
        "jams: the back-off's speed along the curve (0: all in one tick)"),
    NUM("--adapt-go", "M/S", adapt_go, 0.0, 10.0, 1.0, G_ADAPT, AT_ADAPT,
        "real body: no escape while the estimate advances at least this fast (0: off)"),
    NUM("--adapt-go-tau", "S", adapt_go_tau, 0.01, 100.0, 1.0, G_ADAPT, AT_ADAPT,
        "real body: the low-pass of that advance"),
    NUM("--adapt-heading-tau", "S", adapt_heading_tau, 0.0, 100.0, 1.0, G_ADAPT, AT_ADAPT,
        "real body: the directional controller on the estimated travel direction, its "
        "velocity low-passed over S (0: on the body's mean angle)"),
};

/* G_OUT */
static const opt_row_t out_own[] = {
    NAME("--csv", OPT_FILE, "FILE", csv, G_OUT, 0u,
         "one row per control tick (columns: docs/simulator.md)"),
    FLAG("--csv-torques", csv_torques, G_OUT, SNAKE_SIM_AT_CSV,
         "append the joint torques u_1..u_{N-1} to each row"),
    NAME("--curve-csv", OPT_FILE, "FILE", curve_csv, G_OUT, SNAKE_SIM_AT_CURVE,
         "the shape curve's Bezier segments as they are made"),
    NAME("--can", OPT_IFACE, "IFACE", can_iface, G_OUT, 0u,
         "publish the joint references on SocketCAN (e.g. vcan0)"),
    NAME("--pose-log", OPT_FILE, "FILE", pose_log, G_OUT, SNAKE_SIM_AT_LOCAL,
         "the body pose estimate from joint angles, IMU yaw and contacts (docs/pose.md), one "
         "row per control tick; it changes nothing else"),
    NUM("--pose-joint-noise", "DEG", pose_joint_noise, 0.0, 90.0, DEG, G_OUT, AT_POSE,
        "noise on the joint angles the estimator reads (sigma, seeded by --imu-seed)"),
    {.name = "--pose-mu-t",
     .kind = OPT_NUM,
     .arg = "X",
     .lo = 0.0,
     .hi = 10.0,
     .offset = F(pose_mu_t),
     .deflt = "--mu-t",
     .group = G_OUT,
     .where = AT_POSE,
     .help = "the estimator's Coulomb coefficient along a link (its ground model)"},
    {.name = "--pose-mu-n",
     .kind = OPT_NUM,
     .arg = "X",
     .lo = 0.0,
     .hi = 10.0,
     .offset = F(pose_mu_n),
     .deflt = "--mu-n",
     .group = G_OUT,
     .where = AT_POSE,
     .help = "the estimator's Coulomb coefficient across a link"},
    NUM("--max-refused", "F", max_refused, 0.0, 1.0, 1.0, G_OUT, 0u,
        "the share of ticks the controller may refuse (0: one refused tick fails the run)"),
};

/* G_BUS: the robot's side */
static const opt_row_t bus_own[] = {
    NAME("--plant-can", OPT_IFACE, "IFACE", plant_can, G_BUS, 0u,
         "be the robot: model, joint nodes and IMU on IFACE; the controller is snakectl on "
         "the same bus"),
    FLAG("--bus-quantize", bus_quantize, G_BUS, 0u,
         "references and feedback through the bus codecs, in process"),
    NUM("--imu-noise", "DEG", imu_noise, 0.0, 90.0, DEG, G_BUS, AT_PLANT | AT_POSE,
        "IMU yaw noise (sigma); with --pose-log off the bus, on the yaw the estimator reads"),
    NUM("--imu-bias", "DEG", imu_bias, -180.0, 180.0, DEG, G_BUS, AT_PLANT | AT_POSE,
        "IMU yaw bias"),
    INT("--imu-seed", "N", imu_seed, 0, 2147483647, G_BUS, AT_PLANT | AT_POSE, "IMU noise seed"),
    INT("--t-hold", "T", t_hold, 1, 1000, G_BUS, AT_PLANT,
        "joint-node watchdog: hold after T ticks without references"),
    INT("--t-limp", "T", t_limp, 2, 60000, G_BUS, AT_PLANT,
        "joint-node watchdog: limp after T ticks (above --t-hold)"),
    NUM("--bus-loss", "PCT", bus_loss, 0.0, 100.0, 0.01, G_BUS, AT_QUANT,
        "seeded frame loss, each direction, in percent"),
    NUM("--bus-latency-ms", "MS", bus_latency, 0.0, 10000.0, 0.001, G_BUS, AT_QUANT,
        "one-way delay, each direction"),
    INT("--bus-seed", "N", bus_seed, 0, 2147483647, G_BUS, AT_QUANT, "the frame loss seed"),
    {.name = "--bus-blackout",
     .kind = OPT_CUSTOM,
     .arg = "T:LEN",
     .parse = snake_sim_parse_blackout,
     .deflt = "none",
     .group = G_BUS,
     .where = AT_QUANT,
     .help = "no frame either way from T for LEN s"},
};

#define BLOCK(a)                  \
    {                             \
        a, sizeof a / sizeof a[0] \
    }
#define SHARED_BLOCKS                                                                   \
    BLOCK(scenario_shared), BLOCK(robot_shared), BLOCK(sim_shared), BLOCK(ctrl_shared), \
        BLOCK(out_shared), BLOCK(bus_shared)
#define OWN_BLOCKS                                                                          \
    BLOCK(robot_own), BLOCK(sim_own), BLOCK(ctrl_own), BLOCK(obst_own), BLOCK(ctrl_reflex), \
        BLOCK(obst_contact), BLOCK(adapt_own), BLOCK(adapt_escape), BLOCK(adapt_body),      \
        BLOCK(out_own), BLOCK(bus_own)

const opt_block_t snake_sim_shared_blocks[SNAKE_SIM_N_SHARED_BLOCKS] = {SHARED_BLOCKS};
const opt_block_t snake_sim_own_blocks[SNAKE_SIM_N_OWN_BLOCKS] = {OWN_BLOCKS};
static const opt_block_t sim_blocks[] = {SHARED_BLOCKS, OWN_BLOCKS};
/* SNAKE_SIM_N_SHARED_BLOCKS, SNAKE_SIM_N_OWN_BLOCKS (options.h) count the
 * lists: too few is an excess initialiser, too many a negative size here */
typedef char blocks_match[sizeof sim_blocks / sizeof sim_blocks[0] ==
                                  SNAKE_SIM_N_SHARED_BLOCKS + SNAKE_SIM_N_OWN_BLOCKS
                              ? 1
                              : -1];

const opt_table_t snake_sim_table = {
    .prog = "snakesim",
    .usage = "usage: snakesim [--scenario NAME] [options]\n"
             "The closed loop on the host: the firmware's controller drives the planar snake\n"
             "model (docs/simulator.md). Each option's range and default; 'only with' names\n"
             "where it applies (elsewhere it is refused).\n",
    .epilog = "Exit status: 0 done; 2 invalid arguments; 3 the simulated state diverged;\n"
              "4 an output or the CAN interface failed; 5 the controller refused more ticks\n"
              "than --max-refused allows (the outputs are kept); 6 --plant-can: the\n"
              "controller's frames did not come within --start-timeout / --bus-timeout;\n"
              "130 interrupted (SIGINT, SIGTERM).\n",
    .blocks = sim_blocks,
    .n_blocks = sizeof sim_blocks / sizeof sim_blocks[0],
    .groups = snake_sim_groups,
    .n_groups = G_COUNT,
    .where_names = snake_sim_where_names,
    .n_where = SNAKE_SIM_AT_COUNT,
};
