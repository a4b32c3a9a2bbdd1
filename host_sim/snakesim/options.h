/*
 * options.h - snakesim's command line: the options, their scenario defaults,
 * parsing and validation, and the usage text. No I/O besides
 * snake_sim_usage; a bad argument is reported as a status plus a one-line
 * message in the caller's buffer (main prints it and exits 2).
 *
 * Units: the CLI takes degrees for angles (--heading, --joint-limit,
 * --serp-*); the parsed options hold radians. Times in s, lengths in m.
 */
#ifndef SNAKE_SIM_OPTIONS_H
#define SNAKE_SIM_OPTIONS_H

#include <stddef.h>
#include <stdio.h>

#include "snake/status.h"

#define SNAKE_SIM_MAX_SCHED 16
#define SNAKE_SIM_PI        3.14159265358979323846
#define SNAKE_SIM_DEG       (SNAKE_SIM_PI / 180.0)

typedef enum {
    SNAKE_SC_UNDULATION = 0, /* lateral undulation, Fig. 7 (default) */
    SNAKE_SC_CONCERTINA,     /* concertina, Fig. 8 */
    SNAKE_SC_ROLLING,        /* planar lateral rolling, Fig. 9 */
    SNAKE_SC_SERPENOID,      /* the sinusoidal baseline (Remarks 1-2) */
    SNAKE_SC_PEG_FIELD,      /* pegs ahead on isotropic ground (docs/obstacles.md) */
    SNAKE_SC_CORRIDOR,       /* two walls: a channel (docs/obstacles.md) */
    SNAKE_SC_COUNT
} snake_sim_scenario_t;

/* What the adaptive generator knows besides its own contacts. */
enum { SNAKE_SIM_PRIOR_NONE = 0, SNAKE_SIM_PRIOR_SENSOR = 1 };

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
                                * _CONCERTINA or _SERPENOID (--gait lu|concertina|serpenoid) */
    int adapt;                 /* --adapt on: the environment-adaptive generator */
    int prior;                 /* SNAKE_SIM_PRIOR_*: what the adaptive generator is told */
    const char *obstacles;     /* --obstacles FILE (points into argv); NULL = none */
    const char *obstacles_out; /* --obstacles-out FILE: the run's obstacles, written */
    int seed;                  /* --seed S: random peg field (-1: the regular lattice) */
    double density;            /* --density D: pegs per m^2 of the random field */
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
        start_timeout;  /* s: lockstep wait per tick; wait for the other side at start */
    int t_hold, t_limp; /* joint-node watchdog, ticks */
    int stale_ticks;    /* controller node: feedback / IMU stale after this many ticks */
    double bus_loss;    /* --bus-loss PCT (--bus-quantize): frames dropped, each direction, 0..1 */
    double bus_latency; /* --bus-latency-ms (--bus-quantize): one-way delay, s */
    int bus_seed;       /* --bus-seed */
    double blackout_t,
        blackout_len; /* --bus-blackout T:LEN (--bus-quantize): no frame either way, s */
    int help;         /* --help / -h seen: print usage, exit 0 */
} snake_sim_opts_t;

/* The scenario's name on the command line ("lateral-undulation", ...);
 * "?" for a value out of range. */
const char *snake_sim_scenario_name(snake_sim_scenario_t sc);

/* *o = the defaults of scenario sc (Section V of the paper, model-notes.md
 * table 4). SNAKE_E_NULL; SNAKE_E_RANGE for an unknown sc (o untouched). */
snake_status_t snake_sim_opts_default(snake_sim_opts_t *o, snake_sim_scenario_t sc);

/* Parses argv[1..argc-1] (the scenario first, since it sets the defaults;
 * then every option in order). SNAKE_OK with o filled (o->help set if
 * --help or -h is an argument of its own anywhere: the rest is then not
 * parsed); SNAKE_E_RANGE for a bad argument, with the message main prints
 * after "snakesim: " in err[errlen] (e.g. "--links: expected an integer in
 * 2..64, got '99'", or "unknown option '--x' (see snakesim --help)"): one
 * line, control characters in echoed text replaced by '?'; SNAKE_E_NULL for
 * a NULL o, argv or err (errlen 0). o is undefined after a failure. No I/O,
 * no exit: the fuzz target tests/fuzz/fuzz_snakesim_args.c calls it.
 *
 * Values: integers (counts) are decimal only ("010" is ten); numbers are
 * plain decimal ("1.5", "-2e-3"; no hex, inf or nan); --can-base-id takes
 * decimal or 0x hex. A value is never an option: a value starting with
 * "--", or "-h", is refused ("--csv needs a value, got the option
 * '--help'"); write ./--help for such a file. File names may not be empty,
 * and --csv and --curve-csv may not be the same string (main also compares
 * the resolved paths). */
snake_status_t snake_sim_opts_parse(snake_sim_opts_t *o, int argc, char **argv, char *err,
                                    size_t errlen);

/* The heading reference at time t (rad): the last schedule point with
 * sched[i].t <= t, 0 before the first. NULL o: 0. */
double snake_sim_sched_at(const snake_sim_opts_t *o, double t);

/* The controller a scenario runs: the scenario itself, or for peg-field and
 * corridor their --gait (SNAKE_SC_UNDULATION, _CONCERTINA, _SERPENOID). */
int snake_sim_ctrl_kind(const snake_sim_opts_t *o);

/* The usage text. */
void snake_sim_usage(FILE *f);

#endif /* SNAKE_SIM_OPTIONS_H */
