/* SPDX-License-Identifier: MIT
 * scenario.c - model parameters and the controller under test (scenario.h).
 */
#include "scenario.h"

#include <math.h>
#include <stddef.h>

double snake_sim_wrap(double a)
{
    a = fmod(a + SNAKE_SIM_PI, 2.0 * SNAKE_SIM_PI);
    if (a <= 0.0) a += 2.0 * SNAKE_SIM_PI;
    return a - SNAKE_SIM_PI;
}

snake_status_t snake_sim_model_params(const snake_sim_opts_t *o, snake_model_params_t *p)
{
    snake_status_t st;
    if (o == NULL || p == NULL) return SNAKE_E_NULL;
    st = snake_model_params_default(p, o->links);
    if (st != SNAKE_OK) return st;
    p->l = o->half_length;
    p->m = o->mass;
    p->J = o->mass * o->half_length * o->half_length / 3.0;
    p->friction = o->friction;
    p->mu_t = o->mu_t;
    p->mu_n = o->mu_n;
    p->c_t = o->c_t;
    p->c_n = o->c_n;
    p->coulomb_eps = o->coulomb_eps;
    return snake_model_params_check(p);
}

/* The adaptive generator's real body: the estimator with the run's ground
 * model (as --pose-log's, pose.h), at rest at the model's initial centre of
 * mass, the origin. */
static snake_status_t init_body(snake_sim_ctrl_t *c, const snake_sim_opts_t *o)
{
    snake_env_body_config_t b;
    snake_status_t s = snake_env_body_config_default(&b, c->n_links, c->link);
    if (s != SNAKE_OK) return s;
    b.pose.mass = (float)o->mass;
    b.pose.mu_t = (float)o->mu_t;
    b.pose.mu_n = (float)o->mu_n;
    if (o->coulomb_eps > 0.0) b.pose.eps = (float)o->coulomb_eps;
    b.tau = (float)o->adapt_body_tau;
    b.jam_window = (float)o->adapt_jam;
    b.jam_dist = (float)o->adapt_jam_dist;
    b.jam_force = (float)o->adapt_jam_force;
    b.jam_back = (float)o->adapt_jam_back;
    b.jam_hold = (float)o->adapt_jam_hold;
    b.jam_rate = (float)o->adapt_jam_rate;
    b.go_speed = (float)o->adapt_go;
    b.go_tau = (float)o->adapt_go_tau;
    b.heading_tau = (float)o->adapt_heading_tau;
    return snake_env_body_init(&c->env, &b, 0.0f, 0.0f);
}

static snake_status_t init_mg(snake_sim_ctrl_t *c, const snake_sim_opts_t *o)
{
    snake_mg_config_t mcfg;
    snake_env_config_t ecfg;
    snake_gait_t gait;
    snake_status_t s = snake_mg_config_default(&mcfg, c->n_links, c->link);
    mcfg.v_shape = (float)o->v_shape;
    mcfg.k_theta = (float)o->k_theta;
    mcfg.dir_mode = (snake_dir_mode_t)o->dir_mode;
    mcfg.start_mode = (snake_start_mode_t)o->start_mode;
    if (o->dc_g >= 0.0) { /* --dirctl given; the firmware checks the values */
        mcfg.dirctl.turn_gain = (float)o->dc_g;
        mcfg.dirctl.k = (float)o->dc_k;
        mcfg.dirctl.k_i = (float)o->dc_k_i;
        mcfg.dirctl.max_turn = (float)o->dc_max_turn;
    }
    mcfg.joint_limit = (float)o->joint_limit;
    if (s == SNAKE_OK) {
        s = (c->scenario == SNAKE_SC_UNDULATION) ? snake_gait_lateral_undulation(&gait, c->link)
                                                 : snake_gait_concertina(&gait, c->link);
    }
    /* The lead-in enters (16) with half its first half-wave, which centres
     * the wave on the lead-in (docs/directional-control.md). */
    if (s == SNAKE_OK && o->scenario == SNAKE_SC_UNDULATION &&
        o->start_mode == SNAKE_START_LEAD_IN) {
        mcfg.entry_half = (uint16_t)(gait.n / 2u);
    }
    if (s == SNAKE_OK && c->adapt) {
        s = snake_env_config_default(&ecfg, c->link);
        ecfg.r_link = (float)o->link_radius;
        ecfg.lead_max = (float)o->adapt_lead;
        ecfg.press = (float)o->adapt_press;
        ecfg.behind = (float)o->adapt_behind;
        ecfg.support_min = (uint16_t)o->adapt_support;
        ecfg.at_flank = (uint8_t)o->adapt_at;
        ecfg.adv_max = (float)o->adapt_adv_max;
        ecfg.lat_max = (float)o->adapt_lat_max;
        ecfg.slack = (float)o->adapt_slack;
        ecfg.fb_gain = (float)o->adapt_fb;
        ecfg.fb_force = (float)o->adapt_fb_force;
        ecfg.fb_tau = (float)o->adapt_fb_tau;
        ecfg.search_gain = (float)o->adapt_search;
        ecfg.search_ticks = (uint32_t)(o->adapt_search_after / o->dt + 0.5);
        ecfg.escape_amp = (float)o->adapt_escape;
        ecfg.escape_delta = (float)o->adapt_escape_delta;
        ecfg.escape_blend = (float)o->adapt_escape_blend;
        ecfg.escape_force = (float)o->adapt_escape_force;
        ecfg.escape_omega = (float)o->adapt_escape_omega;
        ecfg.escape_k = (float)o->adapt_escape_k;
        ecfg.escape_max_off = (float)o->adapt_escape_max_off;
        ecfg.escape_tau = (float)o->adapt_escape_tau;
        if (s == SNAKE_OK) s = snake_env_init(&c->env, &mcfg, &gait, &ecfg);
        if (s == SNAKE_OK && o->adapt_body) s = init_body(c, o);
        return s;
    }
    if (s == SNAKE_OK) s = snake_mg_init(&c->mg, &mcfg, &gait);
    return s;
}

snake_status_t snake_sim_ctrl_init(snake_sim_ctrl_t *c, const snake_sim_opts_t *o)
{
    if (c == NULL || o == NULL) return SNAKE_E_NULL;
    c->scenario = (snake_sim_scenario_t)snake_sim_ctrl_kind(o);
    c->adapt = o->adapt;
    c->prior = o->prior;
    c->sensor_range = o->sensor_range;
    c->sense_errors = 0u;
    c->n_links = (uint16_t)o->links;
    c->link = (float)(2.0 * o->half_length);
    c->dt = (float)o->dt;
    c->serp_k_offset = o->serp_k_offset;
    c->serp_max_offset = o->serp_max_offset;
    switch (c->scenario) {
    case SNAKE_SC_UNDULATION:
    case SNAKE_SC_CONCERTINA: return init_mg(c, o);
    case SNAKE_SC_ROLLING:
        return snake_deform_init(&c->deform, c->n_links, c->link, (uint16_t)o->roll_joint,
                                 (float)o->roll_s, (float)o->joint_limit);
    case SNAKE_SC_SERPENOID:
        return snake_serpenoid_init(&c->serp, (float)o->serp_amp, (float)o->serp_omega,
                                    (float)o->serp_delta, 0.0f, (float)o->joint_limit);
    case SNAKE_SIM_GAIT_REFLEX: return snake_sim_reflex_init(c, o);
    default: return SNAKE_E_RANGE;
    }
}

/* Remarks 1-2: phi_i = a sin(w t + (i-1) delta) + phi_0, phi_0 a heading
 * offset from a proportional heading controller. With phi_i = theta_i -
 * theta_{i+1}, a negative offset bends every joint to the left (CCW), so
 * turning left needs phi_0 < 0. */
static snake_status_t step_serpenoid(snake_sim_ctrl_t *c, double t, double theta_bar,
                                     double theta_ref, float *phi_ref)
{
    double off = -c->serp_k_offset * snake_sim_wrap(theta_ref - theta_bar);
    snake_status_t s;
    if (off > c->serp_max_offset) off = c->serp_max_offset;
    if (off < -c->serp_max_offset) off = -c->serp_max_offset;
    s = snake_serpenoid_set_offset(&c->serp, (float)off);
    if (s != SNAKE_OK) return s;
    return snake_serpenoid_refs(&c->serp, (float)t, (uint16_t)(c->n_links - 1u), phi_ref);
}

snake_status_t snake_sim_ctrl_step(snake_sim_ctrl_t *c, double t, double theta_bar,
                                   double theta_ref, float *phi_ref)
{
    const uint16_t nj = (uint16_t)(c->n_links - 1u);
    snake_status_t s;
    snake_scp_t scps[3];
    switch (c->scenario) {
    case SNAKE_SC_UNDULATION:
    case SNAKE_SC_CONCERTINA:
        if (c->adapt) {
            snake_env_meas_t m;
            m.phi = c->meas_phi;
            m.dphi = c->meas_dphi;
            m.n_joints = nj;
            m.yaw = c->meas_yaw;
            m.yaw_rate = c->meas_rate;
            s = snake_env_step(&c->env, c->dt, (float)snake_sim_wrap(theta_bar), (float)theta_ref,
                               c->have_meas ? &m : NULL, phi_ref, nj);
            c->have_meas = 0;
            return s;
        }
        return snake_mg_step(&c->mg, c->dt, (float)snake_sim_wrap(theta_bar), (float)theta_ref,
                             phi_ref, nj);
    case SNAKE_SC_ROLLING:
        s = snake_gait_rolling_scps((float)t, c->n_links, c->link, scps);
        if (s == SNAKE_OK) s = snake_deform_step(&c->deform, scps, 3u, phi_ref, nj);
        return s;
    case SNAKE_SC_SERPENOID: return step_serpenoid(c, t, theta_bar, theta_ref, phi_ref);
    case SNAKE_SIM_GAIT_REFLEX: return snake_sim_reflex_step(c, theta_bar, theta_ref, phi_ref);
    default: return SNAKE_E_RANGE;
    }
}

void snake_sim_ctrl_measure(snake_sim_ctrl_t *c, const float *phi, const float *dphi, double yaw,
                            double yaw_rate)
{
    uint16_t i;
    if (c == NULL || phi == NULL || dphi == NULL || c->n_links < 2u) return;
    for (i = 0; i + 1u < c->n_links && i < SNAKE_MAX_JOINTS; ++i) {
        c->meas_phi[i] = (float)remainder((double)phi[i], 2.0 * SNAKE_SIM_PI); /* an encoder's */
        c->meas_dphi[i] = dphi[i] > 1e3f ? 1e3f : (dphi[i] < -1e3f ? -1e3f : dphi[i]);
    }
    c->meas_yaw = (float)remainder(yaw, 2.0 * SNAKE_SIM_PI); /* as the IMU frame carries it */
    c->meas_rate = (float)(yaw_rate > 1e3 ? 1e3 : (yaw_rate < -1e3 ? -1e3 : yaw_rate)); /* gyro */
    c->have_meas = 1;
}

const snake_vsnake_t *snake_sim_ctrl_vsnake(const snake_sim_ctrl_t *c, snake_vec2_t *origin)
{
    snake_vec2_t zero = {0.0f, 0.0f};
    if (c == NULL || origin == NULL) return NULL;
    *origin = zero;
    switch (c->scenario) {
    case SNAKE_SC_UNDULATION:
    case SNAKE_SC_CONCERTINA:
        (void)snake_mg_origin(snake_sim_ctrl_mg(c), origin);
        return &snake_sim_ctrl_mg(c)->vs;
    case SNAKE_SC_ROLLING: return &c->deform.vs;
    default: return NULL;
    }
}

const snake_mg_t *snake_sim_ctrl_mg(const snake_sim_ctrl_t *c)
{
    if (c == NULL || (c->scenario != SNAKE_SC_UNDULATION && c->scenario != SNAKE_SC_CONCERTINA)) {
        return NULL;
    }
    return c->adapt ? &c->env.mg : &c->mg;
}

/* The range sensor's frame: the robot's head point and direction. */
typedef struct {
    snake_sim_ctrl_t *c;
    double hx, hy, hc, hs;
} sensor_ctx_t;

static void observe_cb(void *ctx, double x, double y, double r)
{
    sensor_ctx_t *sc = (sensor_ctx_t *)ctx;
    const double dx = x - sc->hx, dy = y - sc->hy;
    const double fwd = dx * sc->hc + dy * sc->hs, lat = -dx * sc->hs + dy * sc->hc;
    if (snake_env_observe_rel(&sc->c->env, (float)fwd, (float)lat, (float)r) != SNAKE_OK) {
        sc->c->sense_errors++;
    }
}

void snake_sim_ctrl_sense(snake_sim_ctrl_t *c, const snake_sim_env_t *e,
                          const snake_model_params_t *p, const double *x, long k)
{
    double X[SNAKE_SIM_MAX_LINKS], Y[SNAKE_SIM_MAX_LINKS];
    const int n = p->n;
    int i;
    if (c != NULL && e != NULL && c->scenario == (snake_sim_scenario_t)SNAKE_SIM_GAIT_REFLEX) {
        snake_sim_reflex_sense(c, e, p, x);
        return;
    }
    if (c == NULL || e == NULL || !c->adapt || !e->has_world) return;
    for (i = 0; i < n; ++i) {
        if (e->sd[i] != 0.0 &&
            snake_env_contact_force(&c->env, (uint16_t)(i + 1), (float)e->sc[i], (float)e->sd[i],
                                    (float)e->fc[i]) == SNAKE_E_RANGE) {
            c->sense_errors++;
        }
    }
    if (c->prior != SNAKE_SIM_PRIOR_SENSOR || k % 10 != 0) return;
    if (snake_model_positions(p, x, X, Y) != SNAKE_OK) return;
    {
        sensor_ctx_t sc;
        sc.c = c;
        sc.hc = cos(x[n - 1]);
        sc.hs = sin(x[n - 1]);
        sc.hx = X[n - 1] + p->l * sc.hc;
        sc.hy = Y[n - 1] + p->l * sc.hs;
        if (snake_env_scan_begin(&c->env) != SNAKE_OK) return;
        snake_sim_env_scan(e, sc.hx, sc.hy, sc.hc, sc.hs, c->sensor_range, observe_cb, &sc);
        (void)snake_env_scan_end(&c->env);
    }
}
