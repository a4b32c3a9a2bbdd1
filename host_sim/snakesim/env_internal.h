/* SPDX-License-Identifier: MIT
 * env_internal.h - what env.c, env_fields.c and env_obstacles.c share
 * (snakesim's world, env.h); internal, not part of the API.
 */
#ifndef SNAKE_SIM_ENV_INTERNAL_H
#define SNAKE_SIM_ENV_INTERNAL_H

#include <stddef.h>
#include <stdint.h>

#include "env.h"

/* What the obstacle-file reader needs besides the rows: the file's name and
 * the robot's start body (half length N l, capsule radius). */
typedef struct {
    const char *path;
    double body, r_link;
} sim_env_reader_t;

/* The world's random numbers (env_fields.c): xorshift32 in *s (never 0),
 * a uniform in [0, 1) from its top 24 bits, a standard normal (Box-Muller);
 * the fields and the contact sensing's noise draw from them. */
double sim_env_uniform(uint32_t *s);
double sim_env_gauss(uint32_t *s);

/* 1 if a peg (x, y, r), or the wall w, would touch the robot's initial
 * straight body (|x| <= body, y = 0) with 2 cm to spare: a scenario leaves
 * such pegs out, a file's are refused. */
int sim_env_on_start_body(double x, double y, double r, double body, double r_link);
int sim_env_wall_on_start_body(const snake_wall_t *w, double body, double r_link);

/* Append a peg, or a wall {x0, y0, x1, y1, r}; 0 if the world is full. */
int sim_env_add_peg(snake_sim_env_t *e, double x, double y, double r);
int sim_env_add_wall(snake_sim_env_t *e, const double v[5]);

/* The peg-field scenario's fields over x in [x0, x0 + len] (env_fields.c,
 * env.h): the staggered lattice, and density pegs/m^2 of random or
 * clustered darts from seed; pegs on the start body are left out. */
void sim_env_lattice(snake_sim_env_t *e, double x0, double len, double body, double r_link);
void sim_env_random_field(snake_sim_env_t *e, double x0, double len, double density, int seed,
                          double body, double r_link);
void sim_env_clustered_field(snake_sim_env_t *e, double x0, double len, double density, int seed,
                             double body, double r_link);

/* The obstacle file rd->path appended to e (env_obstacles.c): SNAKE_E_IO if
 * it cannot be read, SNAKE_E_RANGE for a bad row, with one line in err. */
snake_status_t sim_env_load_file(snake_sim_env_t *e, const sim_env_reader_t *rd, char *err,
                                 size_t errlen);

#endif
