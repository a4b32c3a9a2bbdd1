#include <stddef.h>
#include "demo_scenario.h"

snake_status_t demo_scenario_init(demo_scenario_t *d, uint16_t n_links)
{
    snake_mg_config_t cfg;
    snake_gait_t gait;
    snake_status_t st;
    uint16_t i;

    if (d == NULL) {
        return SNAKE_E_NULL;
    }
    if (n_links < 2u || n_links > SNAKE_MAX_LINKS || n_links - 1u > SNAKE_CAN_MAX_JOINTS) {
        return SNAKE_E_RANGE;
    }
    st = snake_mg_config_default(&cfg, n_links, DEMO_LINK_LENGTH);
    if (st != SNAKE_OK) {
        return st;
    }
    st = snake_gait_lateral_undulation(&gait, DEMO_LINK_LENGTH);
    if (st != SNAKE_OK) {
        return st;
    }
    st = snake_mg_init(&d->mg, &cfg, &gait);
    if (st != SNAKE_OK) {
        return st;
    }
    d->can.base_id = SNAKE_CAN_DEFAULT_BASE_ID;
    d->can.n_joints = (uint16_t)(n_links - 1u);
    d->tx.sent = 0u;
    d->tx.dropped = 0u;
    d->n_links = n_links;
    d->tick = 0u;
    d->hb_counter = 0u;
    d->last_step = SNAKE_OK;
    d->last_send = SNAKE_OK;
    d->step_errors = 0u;
    for (i = 0; i < SNAKE_MAX_JOINTS; i++) {
        d->phi_ref[i] = 0.0f;
    }
    return snake_can_cfg_check(&d->can);
}

snake_status_t demo_scenario_step(demo_scenario_t *d)
{
    /* Open loop: no robot, so the measured and the wanted heading are 0. */
    d->last_step = snake_mg_step(&d->mg, DEMO_DT, 0.0f, 0.0f, d->phi_ref,
                                 (uint16_t)(d->n_links - 1u));
    if (d->last_step != SNAKE_OK) {
        d->step_errors++;
    }
    return d->last_step;
}

snake_status_t demo_scenario_send(demo_scenario_t *d, const snake_can_port_t *port)
{
    snake_can_frame_t frames[SNAKE_CAN_MAX_REF_FRAMES + 1u];
    size_t n = 0;
    uint32_t k = d->tick + 1u;
    snake_status_t st;

    st = snake_can_encode_refs(&d->can, (uint8_t)(k & 0xFFu), d->phi_ref, frames,
                               SNAKE_CAN_MAX_REF_FRAMES, &n);
    if (st != SNAKE_OK) {
        n = 0;
    }
    if (k % 10u == 0u) {
        snake_can_status_t s;
        s.mode = d->step_errors == 0u ? SNAKE_CAN_MODE_RUN : SNAKE_CAN_MODE_FAULT;
        s.n_joints = (uint8_t)d->can.n_joints;
        s.last_status = (int8_t)d->last_step;
        s.ref_seq = (uint8_t)(k & 0xFFu);
        s.tx_dropped = d->tx.dropped > 0xFFFFu ? (uint16_t)0xFFFFu : (uint16_t)d->tx.dropped;
        s.period_us = (uint16_t)DEMO_PERIOD_US;
        if (snake_can_encode_status(&d->can, &s, &frames[n]) == SNAKE_OK) {
            n++;
        }
    } else if (k % 10u == 5u) {
        snake_can_heartbeat_t hb;
        hb.tick = k;
        hb.counter = d->hb_counter++;
        hb.version = (uint8_t)SNAKE_CAN_PROTOCOL_VERSION;
        if (snake_can_encode_heartbeat(&d->can, &hb, &frames[n]) == SNAKE_OK) {
            n++;
        }
    }
    d->last_send = snake_can_send_frames(port, frames, n, &d->tx);
    d->tick = k;
    return st != SNAKE_OK ? st : d->last_send;
}
