/*
 * options3d.h - snakesim3d's command line: the options, their defaults
 * (some depend on the scenario) and the usage text.
 */
#ifndef SNAKE_OPTIONS3D_H
#define SNAKE_OPTIONS3D_H

#include <stddef.h>
#include <stdio.h>

#include "mjcf3d.h"

typedef enum { SC3_UNDULATION, SC3_ROLLING, SC3_SIDEWINDING, SC3_COUNT } snake3d_scenario_t;

typedef struct {
    snake3d_scenario_t scenario;
    double duration; /* s */
    int links;
    const char *csv; /* NULL: no CSV */
    double dt;       /* control period, s */
    int substeps;    /* physics steps per period */
    int servo_step;  /* 1: the joint controller at every physics step; 0: once per tick */
    double kp, kd, u_max, joint_limit;
    double steer, twist, v_shape, k_theta, turn_at, turn_to, lift, beta_max; /* rad for angles */
    double mu;              /* isotropic friction (rolling, sidewinding) */
    snake_mjcf_params_t mj; /* the model (n_links, friction, timestep set from the above) */
    int quiet, print_mjcf, help;
    int set_kp, set_kd, set_servo, set_mu, set_duration; /* given on the command line */
} snake3d_opts_t;

/* The scenario's name ("lateral-undulation", ...; "?" if out of range). */
const char *snake3d_scenario_name(snake3d_scenario_t sc);

/* Reads argv into o (defaults first, then the scenario's). 0; -1 with one
 * line in err[errlen] ("... (see snakesim3d --help)"): exit 2. With --help
 * anywhere (not as an option's value) o->help is 1 and nothing else is
 * checked. */
int snake3d_opts_parse(snake3d_opts_t *o, int argc, char **argv, char *err, size_t errlen);

/* The usage text. */
void snake3d_usage(FILE *f);

#endif /* SNAKE_OPTIONS3D_H */
