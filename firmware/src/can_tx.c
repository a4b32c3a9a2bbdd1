/* SPDX-License-Identifier: MIT
 * can_tx.c - the per-tick transmit schedule (see snake/can_tx.h).
 */
#include "snake/can_tx.h"

#define NO_MODE 0xFFu

static snake_status_t config_check(const snake_can_tx_config_t *c)
{
    if (snake_can_cfg_check(&c->can) != SNAKE_OK) return SNAKE_E_RANGE;
    if (c->status_every == 0u || c->heartbeat_every == 0u) return SNAKE_E_RANGE;
    return SNAKE_OK;
}

snake_status_t snake_can_tx_config_default(snake_can_tx_config_t *c, uint16_t n_joints)
{
    snake_can_tx_config_t tmp;

    if (c == NULL) return SNAKE_E_NULL;
    tmp.can.base_id = SNAKE_CAN_DEFAULT_BASE_ID;
    tmp.can.n_joints = n_joints;
    tmp.period_us = SNAKE_CAN_TX_DEFAULT_PERIOD_US;
    tmp.status_every = SNAKE_CAN_TX_DEFAULT_EVERY;
    tmp.heartbeat_every = SNAKE_CAN_TX_DEFAULT_EVERY;
    if (config_check(&tmp) != SNAKE_OK) return SNAKE_E_RANGE;
    *c = tmp;
    return SNAKE_OK;
}

snake_status_t snake_can_tx_init(snake_can_tx_t *tx, const snake_can_tx_config_t *c)
{
    if (tx == NULL || c == NULL) return SNAKE_E_NULL;
    if (config_check(c) != SNAKE_OK) return SNAKE_E_RANGE;
    tx->cfg = *c;
    tx->tick = 0u;
    tx->seq = 0u;
    tx->hb_counter = 0u;
    tx->last_mode = NO_MODE;
    tx->last_status = (int8_t)SNAKE_OK;
    tx->sent = 0u;
    tx->dropped = 0u;
    tx->rejected = 0u;
    return SNAKE_OK;
}

static int is_status(snake_status_t s)
{
    return (int)s <= (int)SNAKE_OK && (int)s >= (int)SNAKE_E_IO;
}

/* The STATUS frame of a tick; the configuration was checked, so encoding cannot fail. */
static void put_status(const snake_can_tx_t *tx, uint8_t mode, snake_status_t tick_status,
                       snake_can_frame_t *f)
{
    snake_can_status_t s;
    s.mode = mode;
    s.n_joints = (uint8_t)tx->cfg.can.n_joints;
    s.last_status = (int8_t)tick_status;
    s.ref_seq = tx->seq;
    s.tx_dropped = tx->dropped > 0xFFFFu ? (uint16_t)0xFFFFu : (uint16_t)tx->dropped;
    s.period_us = tx->cfg.period_us;
    (void)snake_can_encode_status(&tx->cfg.can, &s, f);
}

static void put_heartbeat(snake_can_tx_t *tx, snake_can_frame_t *f)
{
    snake_can_heartbeat_t hb;
    hb.tick = tx->tick;
    hb.counter = tx->hb_counter;
    hb.version = (uint8_t)SNAKE_CAN_PROTOCOL_VERSION;
    (void)snake_can_encode_heartbeat(&tx->cfg.can, &hb, f);
    tx->hb_counter = (uint8_t)(tx->hb_counter + 1u);
}

snake_status_t snake_can_tx_build(snake_can_tx_t *tx, const float *phi_ref, uint16_t n_joints,
                                  uint8_t mode, snake_status_t step_status, snake_can_frame_t *out,
                                  size_t cap, size_t *n_out)
{
    snake_status_t enc, tick_status;
    size_t n = 0u;
    uint16_t every;

    if (tx == NULL || phi_ref == NULL || out == NULL || n_out == NULL) return SNAKE_E_NULL;
    if (config_check(&tx->cfg) != SNAKE_OK) return SNAKE_E_RANGE;
    if (cap < SNAKE_CAN_TX_MAX_FRAMES || n_joints != tx->cfg.can.n_joints) return SNAKE_E_RANGE;
    if (mode > SNAKE_CAN_MODE_MAX || !is_status(step_status)) return SNAKE_E_RANGE;

    enc = snake_can_encode_refs(&tx->cfg.can, tx->seq, phi_ref, out, cap, &n);
    if (enc != SNAKE_OK) {
        n = 0u;
        tx->rejected++;
    }
    tick_status = step_status != SNAKE_OK ? step_status : enc;
    if (tx->tick % tx->cfg.status_every == 0u || mode != tx->last_mode ||
        (int8_t)tick_status != tx->last_status) {
        put_status(tx, mode, tick_status, &out[n++]);
    }
    every = tx->cfg.heartbeat_every;
    if (tx->tick % every == (uint32_t)(every / 2u)) {
        put_heartbeat(tx, &out[n++]);
    }
    tx->last_mode = mode;
    tx->last_status = (int8_t)tick_status;
    tx->seq = (uint8_t)(tx->seq + 1u);
    tx->tick++;
    *n_out = n;
    return SNAKE_OK;
}

snake_status_t snake_can_tx_publish(snake_can_tx_t *tx, const snake_can_port_t *port,
                                    const float *phi_ref, uint16_t n_joints, uint8_t mode,
                                    snake_status_t step_status)
{
    snake_can_frame_t frames[SNAKE_CAN_TX_MAX_FRAMES];
    snake_can_tx_stats_t stats = {0u, 0u};
    size_t n = 0u;
    snake_status_t st;

    if (port == NULL || port->send == NULL) return SNAKE_E_NULL;
    st = snake_can_tx_build(tx, phi_ref, n_joints, mode, step_status, frames,
                            SNAKE_CAN_TX_MAX_FRAMES, &n);
    if (st != SNAKE_OK) return st;
    st = snake_can_send_frames(port, frames, n, &stats);
    tx->sent += stats.sent;
    tx->dropped += stats.dropped;
    return st;
}
