/* SPDX-License-Identifier: MIT
 * options.h - snakesim's command line: the options, their scenario defaults,
 * parsing and validation, and the usage text. The options are a table
 * (options_table.c, host_sim/common/opt_table.h); snakectl shares its
 * scenario, controller and bus rows. No I/O besides snake_sim_print_help; a bad
 * argument is reported as a status plus a one-line message in the caller's
 * buffer (main prints it and exits 2).
 *
 * Units: the CLI takes degrees for angles (--heading, --joint-limit,
 * --serp-*); the parsed options hold radians. Times in s, lengths in m.
 */
#ifndef SNAKE_SIM_OPTIONS_H
#define SNAKE_SIM_OPTIONS_H

#include <stddef.h>
#include <stdio.h>

#include "opt_table.h"
#include "sim_const.h"
#include "snake/status.h"

#define SNAKE_SIM_MAX_SCHED 16
#define SNAKE_SIM_PI        SIM_PI /* host_sim/common/sim_const.h */
#define SNAKE_SIM_DEG       SIM_DEG

typedef enum {
    SNAKE_SC_UNDULATION = 0, /* lateral undulation, Fig. 7 (default) */
    SNAKE_SC_CONCERTINA,     /* concertina, Fig. 8 */
    SNAKE_SC_ROLLING,        /* planar lateral rolling, Fig. 9 */
    SNAKE_SC_SERPENOID,      /* the sinusoidal baseline (Remarks 1-2) */
    SNAKE_SC_PEG_FIELD,      /* pegs ahead on isotropic ground (docs/obstacles.md) */
    SNAKE_SC_CORRIDOR,       /* two walls: a channel (docs/obstacles.md) */
    SNAKE_SC_COUNT
} snake_sim_scenario_t;

/* Where an option applies (opt_row_t.where): the context bits of a run,
 * snake_sim_context. The first six are the scenarios (1u << scenario). */
enum {
    SNAKE_SIM_AT_MG = 1u << 6,       /* the motion generator runs here (lu / concertina gait) */
    SNAKE_SIM_AT_SERP = 1u << 7,     /* the serpenoid runs here */
    SNAKE_SIM_AT_ROLL = 1u << 8,     /* lateral rolling runs here */
    SNAKE_SIM_AT_PRED = 1u << 9,     /* the motion generator with --dir-mode predictive */
    SNAKE_SIM_AT_GAIT = 1u << 10,    /* a scenario with --gait: peg-field or corridor */
    SNAKE_SIM_AT_ADAPT = 1u << 11,   /* --adapt on */
    SNAKE_SIM_AT_SENSOR = 1u << 12,  /* --adapt on with --prior sensor */
    SNAKE_SIM_AT_OBST = 1u << 13,    /* obstacles: peg-field, corridor or --obstacles */
    SNAKE_SIM_AT_SEED = 1u << 14,    /* --seed given */
    SNAKE_SIM_AT_COULOMB = 1u << 15, /* --friction coulomb */
    SNAKE_SIM_AT_VISCOUS = 1u << 16, /* --friction viscous */
    SNAKE_SIM_AT_CSV = 1u << 17,     /* --csv given */
    SNAKE_SIM_AT_CURVE = 1u << 18,   /* a shape curve to log: not serpenoid, not on the bus */
    SNAKE_SIM_AT_LOCAL = 1u << 19,   /* not on the bus (the controller's own state is logged) */
    SNAKE_SIM_AT_CAN = 1u << 20,     /* a CAN bus: --can, --plant-can, --bus-quantize, snakectl */
    SNAKE_SIM_AT_BUS = 1u << 21,     /* the closed loop over the bus: --plant-can, --bus-quantize,
                                      * snakectl */
    SNAKE_SIM_AT_SOCKET = 1u << 22,  /* the other side over SocketCAN: --plant-can, snakectl */
    SNAKE_SIM_AT_PLANT = 1u << 23,   /* joint nodes and IMU here: --plant-can, --bus-quantize */
    SNAKE_SIM_AT_CTLNODE = 1u << 24, /* the controller node here: --bus-quantize, snakectl */
    SNAKE_SIM_AT_QUANT = 1u << 25,   /* --bus-quantize */
    SNAKE_SIM_AT_CTRL = 1u << 26,    /* the controller runs here: not --plant-can */
    SNAKE_SIM_AT_POSE = 1u << 27,    /* --pose-log given, off the bus (pose.h) */
    SNAKE_SIM_AT_REFLEX = 1u << 28,  /* the contact-reflex controller runs here (--gait reflex) */
    SNAKE_SIM_AT_COUNT = 29
};

/* --gait reflex: the decentralized contact-reflex controller (snake/reflex.h,
 * docs/reflex.md), a controller of peg-field / corridor, not a scenario. */
enum { SNAKE_SIM_GAIT_REFLEX = SNAKE_SC_COUNT };

/* What the adaptive generator knows besides its own contacts. */
enum { SNAKE_SIM_PRIOR_NONE = 0, SNAKE_SIM_PRIOR_SENSOR = 1 };
/* --field-gen: the random peg field's generator (env.h) */
enum { SNAKE_SIM_FIELD_DARTS = 0, SNAKE_SIM_FIELD_CLUSTERED = 1 };

/* One point of the heading reference schedule. */
typedef struct {
    double t;   /* s, from this time on ... */
    double ref; /* rad, ... the heading reference is this */
} snake_sim_sched_pt_t;

typedef struct {
    snake_sim_scenario_t scenario;
    int links;
    double half_length; /* l of the model (m); the link is 2l long */
    double mass;        /* kg per link */
    int friction;       /* SNAKE_FRICTION_* (model.h) */
    double mu_t, mu_n, c_t, c_n, coulomb_eps;
    double v_shape;      /* m/s */
    double duration, dt; /* s */
    int substeps;
    int integrator; /* SNAKE_INT_* (integrator.h) */
    int step_fixed; /* 1: --step fixed (k equal steps), 0: error controlled with obstacles */
    double step_tol, step_min; /* --step-tol, --step-min (integrator.h, snake_adapt_t) */
    double k_theta;
    int dir_mode;   /* snake_dir_mode_t (snake/motion.h) */
    int start_mode; /* snake_start_mode_t (snake/motion.h) */
    double dc_g, dc_k, dc_k_i,
        dc_max_turn; /* --dirctl (max_turn in rad); g < 0: firmware default */
    snake_sim_sched_pt_t sched[SNAKE_SIM_MAX_SCHED];
    int n_sched;
    double kp, kd, u_max, joint_limit;
    double serp_amp, serp_omega, serp_delta, serp_k_offset, serp_max_offset;
    int roll_joint; /* the rolling scenario's fixed joint, 0..links */
    double roll_s;
    /* obstacles (docs/obstacles.md) */
    int gait;                  /* peg-field / corridor: the controller, SNAKE_SC_UNDULATION,
                                * _CONCERTINA, _SERPENOID or SNAKE_SIM_GAIT_REFLEX
                                * (--gait lu|concertina|serpenoid|reflex) */
    int adapt;                 /* --adapt on: the environment-adaptive generator */
    int prior;                 /* SNAKE_SIM_PRIOR_*: what the adaptive generator is told */
    const char *obstacles;     /* --obstacles FILE (points into argv); NULL = none */
    const char *obstacles_out; /* --obstacles-out FILE: the run's obstacles, written */
    int seed;                  /* --seed S: random peg field (-1: the regular lattice) */
    double density;            /* --density D: pegs per m^2 of the random field */
    int field_gen;             /* --field-gen: SNAKE_SIM_FIELD_DARTS or _CLUSTERED (env.h) */
    double field_length;       /* m, along +x, from field_x0 */
    double corridor_width;     /* m, between the wall surfaces */
    double link_radius, mu_obstacle, k_contact, c_contact; /* world.h */
    double contact_noise, contact_threshold;               /* N: sensing */
    double sensor_range; /* m: the forward range sensor of --prior sensor */
    double adapt_lead;   /* m: envmap lead_max (registration), 1e6 = off */
    double adapt_press;  /* m: envmap press */
    double adapt_behind; /* m: envmap behind */
    int adapt_support;   /* envmap support_min */
    int adapt_at;        /* envmap at_flank: --adapt-at flank|apex */
    double adapt_adv_max, adapt_lat_max, adapt_slack; /* envmap windows, path slack (m) */
    double adapt_fb, adapt_fb_force,
        adapt_fb_tau; /* contact feedback gain (rad), saturation (N), low-pass (s) */
    double adapt_search, adapt_search_after;     /* search: lateral gain, after s without contact */
    double adapt_escape_force, adapt_escape_tau; /* escape also below this force (N), low-pass */
    double adapt_escape_omega;                   /* escape serpenoid frequency (rad/s) */
    double adapt_escape_k, adapt_escape_max_off; /* its heading gain, largest offset (rad) */
    double adapt_escape, adapt_escape_delta, adapt_escape_blend; /* escape: amplitude, phase
                                                                  * shift (rad), cross-fade (s) */
    /* --gait reflex (snake/reflex.h): head wave amplitude (rad), frequency
     * (rad/s), speed along the body (m/s), what travels (0 references .. 1
     * measured angles), reflex gain (rad), its saturation force (N) and
     * low-pass (s), heading gain, largest heading offset (rad) */
    double reflex_amp, reflex_omega, reflex_v, reflex_follow, reflex_gain, reflex_force, reflex_tau,
        reflex_k, reflex_max_offset;
    int adapt_body;        /* --adapt-body on: the map through the estimated real body */
    double adapt_body_tau; /* s: its registration's low-pass */
    double adapt_jam;      /* s: jam window (0: off) */
    double adapt_jam_dist, adapt_jam_force, adapt_jam_back, adapt_jam_hold; /* m, N, m, s */
    double adapt_jam_rate;         /* m/s: the back-off's speed (0: in one tick) */
    double adapt_go, adapt_go_tau; /* m/s, s: no escape while the estimate advances */
    double adapt_heading_tau;      /* s: the heading from the estimated travel (0: theta_bar) */
    int contact_log;    /* --contact-log: the contact/energy columns even without obstacles */
    double max_refused; /* share of ticks the controller may refuse (0: none) */
    const char *csv, *curve_csv, *can_iface; /* point into argv; NULL = off */
    unsigned can_base;
    int realtime, quiet;
    int csv_torques; /* --csv-torques: u_1..u_{N-1} appended to each CSV row */
    /* the closed loop over the bus (sim_bus.h) */
    const char *plant_can; /* --plant-can IFACE: this process is the robot; NULL = off */
    const char *ctl_csv;   /* snakectl --ctl-csv: the controller's per-tick view */
    int lockstep;          /* --lockstep (default with --plant-can / snakectl unless --realtime) */
    int bus_quantize;      /* --bus-quantize: refs and feedback through the codecs, in process */
    int can_fd;            /* --can-fd: references as CAN FD frames */
    double imu_noise, imu_bias; /* rad (CLI: degrees) */
    int imu_seed;
    double bus_timeout,
        start_timeout;           /* s: lockstep wait per tick; wait for the other side at start */
    int t_hold, t_limp;          /* joint-node watchdog, ticks */
    int stale_ticks;             /* controller node: feedback / IMU stale after this many ticks */
    const char *pose_log;        /* --pose-log FILE: the body pose estimate per tick (pose.h) */
    double pose_joint_noise;     /* rad: noise on the joint angles the estimator reads */
    double pose_mu_t, pose_mu_n; /* the estimator's ground coefficients (< 0: the run's) */
    double bus_loss;    /* --bus-loss PCT (--bus-quantize): frames dropped, each direction, 0..1 */
    double bus_latency; /* --bus-latency-ms (--bus-quantize): one-way delay, s */
    int bus_seed;       /* --bus-seed */
    double blackout_t,
        blackout_len; /* --bus-blackout T:LEN (--bus-quantize): no frame either way, s */
    int help;         /* OPT_HELP (--help, -h), OPT_HELP_MARKDOWN, OPT_LIST (opt_table.h) seen:
                       * print it, exit 0; 0: none */
} snake_sim_opts_t;

/* The scenario's name on the command line ("lateral-undulation", ...);
 * "?" for a value out of range. */
const char *snake_sim_scenario_name(snake_sim_scenario_t sc);

/* *o = the defaults of scenario sc (Section V of the paper, model-notes.md
 * table 4). SNAKE_E_NULL; SNAKE_E_RANGE for an unknown sc (o untouched). */
snake_status_t snake_sim_opts_default(snake_sim_opts_t *o, snake_sim_scenario_t sc);

/* Parses argv[1..argc-1] (the scenario first, since it sets the defaults;
 * then every option in order) with snakesim's table. SNAKE_OK with o
 * filled (o->help set if a built-in such as --help or -h is an argument of
 * its own anywhere: the rest is then not parsed); SNAKE_E_RANGE for a bad
 * argument, with the message main prints after "snakesim: " in err[errlen]
 * (e.g. "--links: expected an integer in 2..64, got '99'", "unknown option
 * '--x' (see snakesim --help)", "--seed: only with --scenario peg-field (see
 * snakesim --help)"): one line; SNAKE_E_NULL for a NULL o, argv or err
 * (errlen 0). o is undefined after a failure. No I/O, no exit: the fuzz
 * target tests/fuzz/fuzz_snakesim_args.c calls it.
 *
 * Values (opt_table.h): integers (counts) are decimal only ("010" is ten);
 * numbers are plain decimal ("1.5", "-2e-3"; no hex, inf or nan);
 * --can-base-id takes decimal or 0x hex. A value is never an option; file
 * and interface names may not be empty, and --csv and --curve-csv may not
 * be the same string (main also compares the resolved paths). An option
 * that does not apply to the run (its row's where, snake_sim_context) is
 * refused. */
snake_status_t snake_sim_opts_parse(snake_sim_opts_t *o, int argc, char **argv, char *err,
                                    size_t errlen);

/* The heading reference at time t (rad): the last schedule point with
 * sched[i].t <= t, 0 before the first. NULL o: 0. */
double snake_sim_sched_at(const snake_sim_opts_t *o, double t);

/* The controller a scenario runs: the scenario itself, or for peg-field and
 * corridor their --gait (SNAKE_SC_UNDULATION, _CONCERTINA, _SERPENOID,
 * SNAKE_SIM_GAIT_REFLEX). */
int snake_sim_ctrl_kind(const snake_sim_opts_t *o);

/* The same for another table sharing snakesim's rows (snakectl's): ctx_fixed
 * is ORed into the context bits of the run (snakectl: SNAKE_SIM_AT_BUS | ...). */
snake_status_t snake_sim_opts_parse_table(const opt_table_t *t, unsigned ctx_fixed,
                                          snake_sim_opts_t *o, int argc, char **argv, char *err,
                                          size_t errlen);

/* --bus-quantize's in-process bus: the frames one direction holds in
 * flight (sim_bus.h). A run needs (delay ticks + 1) x the frames of a tick
 * (--links one way, the controller's SNAKE_CN_MAX_FRAMES the other); the
 * options refuse a --bus-latency-ms that needs more, so no frame is dropped
 * for want of room. */
#define SNAKE_SIM_BUS_QUEUE 16384

/* --bus-latency-ms in whole ticks (rounded up): a frame sent at tick k is
 * delivered at tick k + this. */
long snake_sim_bus_delay_ticks(const snake_sim_opts_t *o);

/* The context bits of a parsed run (see SNAKE_SIM_AT_*); ctx_fixed as above. */
unsigned snake_sim_context(const snake_sim_opts_t *o, unsigned ctx_fixed);

/* snakesim's table and the blocks it is made of (options_table.c; one
 * array of rows per option group): the rows snakectl shares, then
 * snakesim's own. where_names / groups: the phrases of the context bits and
 * the group titles, for another table. */
extern const opt_table_t snake_sim_table;
#define SNAKE_SIM_N_SHARED_BLOCKS 6
#define SNAKE_SIM_N_OWN_BLOCKS    11
extern const opt_block_t snake_sim_shared_blocks[SNAKE_SIM_N_SHARED_BLOCKS];
extern const opt_block_t snake_sim_own_blocks[SNAKE_SIM_N_OWN_BLOCKS];
extern const char *const snake_sim_where_names[SNAKE_SIM_AT_COUNT];
#define SNAKE_SIM_N_GROUPS  8
#define SNAKE_SIM_GROUP_BUS 7 /* "closed loop over the bus" */
extern const char *const snake_sim_groups[SNAKE_SIM_N_GROUPS];

/* The help text of table t (o->help: OPT_HELP plain, OPT_HELP_MARKDOWN,
 * OPT_LIST the names) on f, the defaults of every scenario shown. 0; -1 on a
 * write error. */
int snake_sim_print_help(FILE *f, const opt_table_t *t, int what);

#endif /* SNAKE_SIM_OPTIONS_H */
