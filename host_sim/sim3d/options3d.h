/* SPDX-License-Identifier: MIT
 * options3d.h - snakesim3d's command line: the options as a table on
 * host_sim/common/opt_table.h (one row each: range, default, where it
 * applies, help), their defaults (some depend on the scenario) and the
 * --help text generated from the rows.
 */
#ifndef SNAKE_OPTIONS3D_H
#define SNAKE_OPTIONS3D_H

#include <stddef.h>
#include <stdio.h>

#include "mjcf3d.h"

typedef enum { SC3_UNDULATION, SC3_ROLLING, SC3_SIDEWINDING, SC3_COUNT } snake3d_scenario_t;

typedef struct {
    int scenario;    /* a snake3d_scenario_t */
    double duration; /* s */
    int links;
    const char *csv;                 /* NULL: no CSV */
    const char *qpos_csv;            /* --qpos-csv; NULL: none */
    const char *can_iface, *can_log; /* --can, --can-log; NULL: off */
    int can_base;                    /* --can-base-id */
    double dt;                       /* control period, s */
    int substeps;                    /* physics steps per period */
    int servo_step; /* 1: the joint controller at every physics step; 0: once per tick */
    double kp, kd, u_max, joint_limit;
    double steer, twist, v_shape, k_theta, turn_at, turn_to, lift, beta_max; /* rad for angles */
    int rolling_arc;           /* 0 the paper's arc (3 SCPs), 1 the conical arc (steer3d.h) */
    double cone;               /* --cone-slope: the conical arc's curvature slope (fixed steer) */
    double hdg_kp, hdg_ki;     /* --hdg-kp, --hdg-ki: the heading PI on the cone (0: off) */
    double turn2_at, turn2_to; /* the heading reference's second step (s, rad) */
    double mu;                 /* isotropic friction (rolling, sidewinding) */
    snake_mjcf_params_t mj;    /* the model (n_links, friction, timestep set from the above) */
    int quiet, print_mjcf;
    int help; /* OPT_HELP, OPT_HELP_MARKDOWN or OPT_LIST (opt_table.h) seen: nothing else read */
} snake3d_opts_t;

/* The scenario's name ("lateral-undulation", ...; "?" if out of range). */
const char *snake3d_scenario_name(int sc);

/* Reads argv into o: the scenario first, then its defaults, then the other
 * options, then the checks across them (an option that does not apply to
 * the scenario, a --duration below one control period). 0; -1 with one
 * line in err[errlen] (exit 2). With --help, -h, --help-markdown or
 * --list-options anywhere (not as an option's value) o->help is set and
 * nothing else is read. */
int snake3d_opts_parse(snake3d_opts_t *o, int argc, char **argv, char *err, size_t errlen);

/* The text o->help asks for, on f: --help, --help-markdown (the option
 * list for docs/sim3d.md) or --list-options. 0; -1 if writing f failed. */
int snake3d_print_help(FILE *f, int what);

#endif /* SNAKE_OPTIONS3D_H */
