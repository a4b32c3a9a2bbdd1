/* SPDX-License-Identifier: MIT
 * options_values.h - the values of snakesim's options that are more than
 * one number or word (options_table.c's custom rows; opt_table.h's
 * opt_parse_fn / opt_show_fn): the scenario, the heading schedule, the
 * predictive controller's gains, the bus blackout.
 */
#ifndef SNAKE_SIM_OPTIONS_VALUES_H
#define SNAKE_SIM_OPTIONS_VALUES_H

#include <stddef.h>

int snake_sim_parse_scenario(void *opts, const char *name, const char *v, char *err, size_t errlen);
void snake_sim_show_scenario(const void *opts, char *buf, size_t len);
/* --heading T:DEG[,T:DEG...] */
int snake_sim_parse_sched(void *opts, const char *name, const char *s, char *err, size_t errlen);
void snake_sim_show_sched(const void *opts, char *buf, size_t len);
/* --dirctl G,K,KI,MAXDEG; shown: the firmware's defaults */
int snake_sim_parse_dirctl(void *opts, const char *name, const char *s, char *err, size_t errlen);
void snake_sim_show_dirctl(const void *opts, char *buf, size_t len);
/* --bus-blackout T:LEN */
int snake_sim_parse_blackout(void *opts, const char *name, const char *v, char *err, size_t errlen);

#endif /* SNAKE_SIM_OPTIONS_VALUES_H */
