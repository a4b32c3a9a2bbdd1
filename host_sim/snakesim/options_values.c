/* SPDX-License-Identifier: MIT
 * options_values.c - the custom option values (options_values.h).
 */
#include "options_values.h"

#include <stdio.h>
#include <string.h>

#include "options.h"
#include "sim_num.h"
#include "snake/motion.h"

#define DEG SNAKE_SIM_DEG

static const char *const scenario_names[SNAKE_SC_COUNT] = {
    "lateral-undulation", "concertina", "lateral-rolling", "serpenoid", "peg-field", "corridor"};

const char *snake_sim_scenario_name(snake_sim_scenario_t sc)
{
    return ((int)sc >= 0 && sc < SNAKE_SC_COUNT) ? scenario_names[sc] : "?";
}

int snake_sim_parse_scenario(void *opts, const char *name, const char *v, char *err, size_t errlen)
{
    snake_sim_opts_t *o = opts;
    int k;
    (void)name;
    for (k = 0; k < SNAKE_SC_COUNT; ++k) {
        if (strcmp(v, scenario_names[k]) == 0) {
            o->scenario = (snake_sim_scenario_t)k;
            return OPT_PARSED;
        }
    }
    snprintf(err, errlen,
             "unknown scenario '%s'; choose lateral-undulation, concertina, lateral-rolling, "
             "serpenoid, peg-field or corridor",
             v);
    return OPT_ERROR_SEE;
}

void snake_sim_show_scenario(const void *opts, char *buf, size_t len)
{
    snprintf(buf, len, "%s", snake_sim_scenario_name(((const snake_sim_opts_t *)opts)->scenario));
}

/* --heading T:DEG[,T:DEG...] */
int snake_sim_parse_sched(void *opts, const char *name, const char *s, char *err, size_t errlen)
{
    snake_sim_opts_t *o = opts;
    char buf[512];
    char *tok, *save = NULL;
    if (strlen(s) >= sizeof buf)
        return snprintf(err, errlen, "%s: schedule too long", name), OPT_ERROR_SEE;
    strcpy(buf, s);
    o->n_sched = 0;
    for (tok = strtok_r(buf, ",", &save); tok != NULL; tok = strtok_r(NULL, ",", &save)) {
        snake_sim_sched_pt_t *pt = &o->sched[o->n_sched];
        char *colon = strchr(tok, ':');
        if (colon == NULL || o->n_sched >= SNAKE_SIM_MAX_SCHED) {
            snprintf(err, errlen, "%s: expected T:DEG[,T:DEG...] (at most 16), got '%s'", name, s);
            return OPT_ERROR_SEE;
        }
        *colon = '\0';
        if (sim_parse_num("--heading (time)", tok, 0.0, 1e9, &pt->t, err, errlen) != 0 ||
            sim_parse_num("--heading (degrees)", colon + 1, -360.0, 360.0, &pt->ref, err, errlen) !=
                0) {
            return OPT_ERROR;
        }
        pt->ref *= DEG;
        if (o->n_sched > 0 && pt->t <= o->sched[o->n_sched - 1].t) {
            snprintf(err, errlen, "%s: times must increase, got '%s'", name, s);
            return OPT_ERROR_SEE;
        }
        o->n_sched++;
    }
    if (o->n_sched == 0) return snprintf(err, errlen, "%s: empty schedule", name), OPT_ERROR_SEE;
    return OPT_PARSED;
}

void snake_sim_show_sched(const void *opts, char *buf, size_t len)
{
    const snake_sim_opts_t *o = opts;
    size_t used = 0;
    int i;
    buf[0] = '\0';
    for (i = 0; i < o->n_sched && used < len; ++i) {
        used += (size_t)snprintf(buf + used, len - used, "%s%g:%g", i > 0 ? "," : "", o->sched[i].t,
                                 o->sched[i].ref / DEG);
    }
    if (o->n_sched == 0) snprintf(buf, len, "0:0");
}

/* --dirctl G,K,KI,MAXDEG: four numbers within the ranges the firmware's
 * check takes (dirctl.h: g in [0.1, 2], k in (0, 2], k_i in [0, 1],
 * max_turn in (0, 90] degrees), each refused by name. */
static const struct {
    const char *name;
    double lo, hi;
    int lo_open;
} dirctl_parts[4] = {{"--dirctl G", 0.1, 2.0, 0},
                     {"--dirctl K", 0.0, 2.0, 1},
                     {"--dirctl KI", 0.0, 1.0, 0},
                     {"--dirctl MAXDEG", 0.0, 90.0, 1}};

int snake_sim_parse_dirctl(void *opts, const char *name, const char *s, char *err, size_t errlen)
{
    snake_sim_opts_t *o = opts;
    double *dst[4];
    char buf[128];
    char *tok[5], *save = NULL;
    int n = 0, k;
    dst[0] = &o->dc_g;
    dst[1] = &o->dc_k;
    dst[2] = &o->dc_k_i;
    dst[3] = &o->dc_max_turn;
    if (strlen(s) >= sizeof buf) goto bad;
    strcpy(buf, s);
    for (tok[0] = strtok_r(buf, ",", &save); tok[n] != NULL && n < 4;)
        tok[++n] = strtok_r(NULL, ",", &save);
    if (n != 4 || tok[4] != NULL) goto bad; /* four numbers, then each in its range */
    for (k = 0; k < 4; ++k) {
        if (sim_parse_num(dirctl_parts[k].name, tok[k], dirctl_parts[k].lo, dirctl_parts[k].hi,
                          dst[k], err, errlen) != 0)
            return OPT_ERROR;
        if (dirctl_parts[k].lo_open && !(*dst[k] > dirctl_parts[k].lo)) {
            snprintf(err, errlen, "%s: must be above %g, got '%s'", dirctl_parts[k].name,
                     dirctl_parts[k].lo, tok[k]);
            return OPT_ERROR_SEE;
        }
    }
    o->dc_max_turn *= DEG;
    return OPT_PARSED;
bad:
    snprintf(err, errlen, "%s: expected G,K,KI,MAXDEG, got '%s'", name, s);
    return OPT_ERROR_SEE;
}

/* The firmware's predictive controller defaults (snake_mg_config_default). */
void snake_sim_show_dirctl(const void *opts, char *buf, size_t len)
{
    snake_mg_config_t m;
    (void)opts;
    if (snake_mg_config_default(&m, 10u, 0.2f) != SNAKE_OK) {
        snprintf(buf, len, "the firmware's");
        return;
    }
    snprintf(buf, len, "%g,%g,%g,%g (the firmware's)", (double)m.dirctl.turn_gain,
             (double)m.dirctl.k, (double)m.dirctl.k_i, (double)m.dirctl.max_turn / DEG);
}

/* --bus-blackout T:LEN */
int snake_sim_parse_blackout(void *opts, const char *name, const char *v, char *err, size_t errlen)
{
    snake_sim_opts_t *o = opts;
    char b[64], *c;
    if (strlen(v) >= sizeof b || (c = strchr(strcpy(b, v), ':')) == NULL) {
        snprintf(err, errlen, "%s: expected T:LEN in s, got '%s'", name, v);
        return OPT_ERROR_SEE;
    }
    *c = '\0';
    if (sim_parse_num("--bus-blackout (start)", b, 0.0, 1e7, &o->blackout_t, err, errlen) != 0 ||
        sim_parse_num("--bus-blackout (length)", c + 1, 0.0, 1e7, &o->blackout_len, err, errlen) !=
            0) {
        return OPT_ERROR;
    }
    return OPT_PARSED;
}
