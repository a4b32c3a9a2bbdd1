/* SPDX-License-Identifier: MIT
 * ctrl3d.c - the firmware's 3-D controller in snakesim3d (ctrl3d.h).
 */
#include "ctrl3d.h"

#include <stdio.h>

#include "snake/gait.h"
#include "sim_const.h"

/* Lateral rolling on the conical arc (steer3d.h): SNAKE_CONE3_SCPS SCPs,
 * joint N/2 at the middle one; the cone fixed or the heading PI's. */
static snake_status_t init_conical(snake3d_ctrl_t *c, const snake3d_opts_t *o, char *err,
                                   size_t errlen)
{
    snake_scp3_t scps[SNAKE_CONE3_SCPS];
    float cmax = 0.0f;
    snake_status_t st = snake_cone3_default(&c->cone);
    c->conical = 1;
    c->cone.cone = (float)o->cone;
    c->pi_on = o->hdg_kp > 0.0 || o->hdg_ki > 0.0;
    if (st == SNAKE_OK) st = snake_cone3_max((uint16_t)c->n, c->link, c->cone.angle, &cmax);
    if (st == SNAKE_OK && c->pi_on)
        st = snake_hdg_pi_init(&c->pi, (float)o->hdg_kp, (float)o->hdg_ki, cmax);
    if (st != SNAKE_OK) {
        snprintf(err, errlen, "--links %d: refused by the firmware's conical arc (%s)", c->n,
                 snake_status_str(st));
        return st;
    }
    st = snake_deform3_init(&c->deform, (uint16_t)c->n, c->link, (uint16_t)(c->n / 2),
                            (float)(SNAKE_CONE3_SCPS / 2u), (float)o->joint_limit);
    if (st == SNAKE_OK) st = snake_gait3_cone_scps(0.0f, (uint16_t)c->n, c->link, &c->cone, scps);
    if (st != SNAKE_OK) {
        snprintf(err, errlen,
                 "--cone-slope %g: refused by the firmware's conical arc (%s; |cone| <= %.3f "
                 "at --links %d)",
                 o->cone, snake_status_str(st), (double)cmax, c->n);
    }
    return st;
}

/* Lateral rolling: the deformed curve through three SCPs about joint N/2. */
static snake_status_t init_rolling(snake3d_ctrl_t *c, const snake3d_opts_t *o, char *err,
                                   size_t errlen)
{
    snake_scp3_t scps[3];
    snake_status_t st = snake_roll3_default(&c->roll, c->link);
    if (st != SNAKE_OK) {
        snprintf(err, errlen, "the firmware's rolling gait refused its defaults (%s)",
                 snake_status_str(st));
        return st;
    }
    c->roll.steer = (float)o->steer;
    c->roll.twist = (float)o->twist;
    st = snake_deform3_init(&c->deform, (uint16_t)c->n, c->link, (uint16_t)(c->n / 2), 1.0f,
                            (float)o->joint_limit);
    if (st != SNAKE_OK) {
        snprintf(err, errlen, "--links %d: refused by the firmware's 3-D curve deformation (%s)",
                 c->n, snake_status_str(st));
        return st;
    }
    st = snake_gait3_rolling_scps(0.0f, (uint16_t)c->n, c->link, &c->roll, scps);
    if (st != SNAKE_OK) {
        snake_roll3_t no_twist = c->roll;
        no_twist.twist = 0.0f;
        if (snake_gait3_rolling_scps(0.0f, (uint16_t)c->n, c->link, &no_twist, scps) != SNAKE_OK) {
            snprintf(err, errlen,
                     "--steer %g: refused by the firmware's rolling gait (the end angle %g deg x "
                     "(1 + |steer|) must stay below 90 deg)",
                     o->steer, (double)c->roll.angle / SIM_DEG);
        } else {
            snprintf(err, errlen, "--twist %g: refused by the firmware's rolling gait (%s)",
                     o->twist / SIM_DEG, snake_status_str(st));
        }
    }
    return st;
}

/* Undulation (the planar gait lifted to 3-D) or sidewinding: the motion
 * generator. */
static snake_status_t init_generator(snake3d_ctrl_t *c, const snake3d_opts_t *o, char *err,
                                     size_t errlen)
{
    snake_mg_config_t cfg;
    snake_gait3_t g3;
    snake_status_t st = snake_mg_config_default(&cfg, (uint16_t)c->n, c->link);
    if (st != SNAKE_OK) {
        snprintf(err, errlen, "--links %d: refused by the firmware's motion generator (%s)", c->n,
                 snake_status_str(st));
        return st;
    }
    cfg.start_mode = SNAKE_START_PAPER; /* the 3-D generator's only start */
    cfg.v_shape = (float)o->v_shape;
    cfg.k_theta = (float)o->k_theta; /* sidewinding: 0 unless --k-theta */
    cfg.joint_limit = (float)o->joint_limit;
    if (c->sc == SC3_UNDULATION) {
        snake_gait_t g;
        st = snake_gait_lateral_undulation(&g, c->link);
        if (st == SNAKE_OK) st = snake_gait3_from_planar(&g3, &g);
        if (st != SNAKE_OK) {
            snprintf(err, errlen,
                     "the firmware's lateral-undulation gait refused its defaults (%s)",
                     snake_status_str(st));
            return st;
        }
    } else {
        st = snake_gait3_sidewinding(&g3, c->link, (float)o->lift, (float)o->beta_max);
        if (st != SNAKE_OK) {
            snprintf(err, errlen,
                     "--lift %g, --beta %g: refused by the firmware's sidewinding gait (%s)",
                     o->lift, o->beta_max / SIM_DEG, snake_status_str(st));
            return st;
        }
    }
    st = snake_mg3_init(&c->mg, &cfg, &g3);
    if (st != SNAKE_OK) {
        snprintf(err, errlen,
                 "--v-shape %g, --k-theta %g: refused by the firmware's motion generator (%s)",
                 o->v_shape, o->k_theta, snake_status_str(st));
    }
    return st;
}

snake_status_t snake3d_ctrl_init(snake3d_ctrl_t *c, const snake3d_opts_t *o, char *err,
                                 size_t errlen)
{
    if (c == NULL || o == NULL || err == NULL || errlen == 0u) return SNAKE_E_NULL;
    c->sc = (snake3d_scenario_t)o->scenario;
    c->n = o->links;
    c->link = (float)(2.0 * o->mj.half_length);
    c->dt = (float)o->dt;
    c->turn_at = o->turn_at;
    c->turn_to = o->turn_to;
    c->turn2_at = o->turn2_at;
    c->turn2_to = o->turn2_to;
    c->conical = 0;
    c->pi_on = 0;
    if (c->sc == SC3_ROLLING && o->rolling_arc) return init_conical(c, o, err, errlen);
    return c->sc == SC3_ROLLING ? init_rolling(c, o, err, errlen)
                                : init_generator(c, o, err, errlen);
}

snake_status_t snake3d_ctrl_tick(snake3d_ctrl_t *c, double t, double heading, float *yaw_ref,
                                 float *pitch_ref)
{
    const uint16_t nj = (uint16_t)(c->n - 1);
    const double ref = t >= c->turn2_at ? c->turn2_to : (t >= c->turn_at ? c->turn_to : 0.0);
    if (c->conical) {
        snake_scp3_t scps[SNAKE_CONE3_SCPS];
        snake_status_t st = SNAKE_OK;
        if (c->pi_on)
            st = snake_hdg_pi_step(&c->pi, c->dt, (float)heading, (float)ref, &c->cone.cone);
        if (st == SNAKE_OK)
            st = snake_gait3_cone_scps((float)t, (uint16_t)c->n, c->link, &c->cone, scps);
        if (st != SNAKE_OK) return st;
        return snake_deform3_step(&c->deform, scps, SNAKE_CONE3_SCPS, yaw_ref, pitch_ref, nj);
    }
    if (c->sc == SC3_ROLLING) {
        snake_scp3_t scps[3];
        snake_status_t st =
            snake_gait3_rolling_scps((float)t, (uint16_t)c->n, c->link, &c->roll, scps);
        if (st != SNAKE_OK) return st;
        return snake_deform3_step(&c->deform, scps, 3u, yaw_ref, pitch_ref, nj);
    } else {
        return snake_mg3_step(&c->mg, c->dt, (float)heading, (float)ref, yaw_ref, pitch_ref, nj);
    }
}
