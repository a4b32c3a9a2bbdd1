/* SPDX-License-Identifier: MIT
 * sim_can.c - the simulator's CAN glue (sim_can.h): socket + schedule.
 */
#include "sim_can.h"

#include <stdio.h>
#include <string.h>

static snake_status_t config_error(uint16_t base_id, uint16_t n_joints, char *err, size_t errlen)
{
    if (err != NULL && errlen > 0u) {
        if (n_joints < 1u || n_joints > SNAKE_CAN_MAX_JOINTS) {
            snprintf(err, errlen, "sim_can: n_joints %u outside 1..%u", (unsigned)n_joints,
                     (unsigned)SNAKE_CAN_MAX_JOINTS);
        } else {
            snprintf(err, errlen, "sim_can: base id 0x%X above 0x%X", (unsigned)base_id,
                     (unsigned)SNAKE_CAN_MAX_BASE_ID);
        }
    }
    return SNAKE_E_RANGE;
}

snake_status_t sim_can_open(sim_can_t *s, const char *iface, uint16_t base_id, uint16_t n_joints,
                            char *err, size_t errlen)
{
    snake_can_tx_config_t cfg;
    snake_status_t st;
    if (s == NULL || iface == NULL) {
        if (err != NULL && errlen > 0u) {
            snprintf(err, errlen, "sim_can: NULL argument");
        }
        return SNAKE_E_NULL;
    }
    memset(s, 0, sizeof *s);
    s->sock.fd = -1;
    st = snake_can_tx_config_default(&cfg, n_joints);
    if (st == SNAKE_OK) {
        cfg.can.base_id = base_id;
        st = snake_can_tx_init(&s->tx, &cfg);
    }
    if (st != SNAKE_OK) {
        return config_error(base_id, n_joints, err, errlen);
    }
    st = snake_socketcan_open(&s->sock, iface, 1, err, errlen);
    if (st != SNAKE_OK) {
        return st;
    }
    s->port = snake_socketcan_port(&s->sock);
    s->is_open = 1;
    return SNAKE_OK;
}

snake_status_t sim_can_set_period_us(sim_can_t *s, uint16_t period_us)
{
    snake_can_tx_config_t cfg;
    if (s == NULL || !s->is_open) {
        return SNAKE_E_NULL;
    }
    if (s->tx.tick != 0u) {
        return SNAKE_E_RANGE;
    }
    cfg = s->tx.cfg;
    cfg.period_us = period_us;
    return snake_can_tx_init(&s->tx, &cfg);
}

snake_status_t sim_can_publish(sim_can_t *s, const float *phi_ref, uint16_t n_joints, uint8_t mode,
                               snake_status_t step_status)
{
    snake_status_t st;
    uint32_t sent0, dropped0, rejected0;
    if (s == NULL || !s->is_open) {
        return SNAKE_E_NULL;
    }
    if (mode > SNAKE_CAN_MODE_MAX) {
        mode = SNAKE_CAN_MODE_FAULT;
    }
    sent0 = s->tx.sent;
    dropped0 = s->tx.dropped;
    rejected0 = s->tx.rejected;
    st = snake_can_tx_publish(&s->tx, &s->port, phi_ref, n_joints, mode, step_status);
    if (st != SNAKE_OK && st != SNAKE_E_IO) {
        s->rejected++; /* refused: nothing built, nothing sent */
        return st;
    }
    /* (differences: the schedule's 32-bit counters may wrap on long runs) */
    s->sent += (uint32_t)(s->tx.sent - sent0);
    s->dropped += (uint32_t)(s->tx.dropped - dropped0);
    s->rejected += (uint32_t)(s->tx.rejected - rejected0);
    return st;
}

void sim_can_summary(const sim_can_t *s, char *buf, size_t len)
{
    if (buf == NULL || len == 0u) {
        return;
    }
    if (s == NULL) {
        snprintf(buf, len, "can: (none)");
        return;
    }
    snprintf(buf, len, "can %s: ticks %lu, frames sent %llu, dropped %llu, ticks rejected %llu",
             s->sock.ifname, (unsigned long)s->tx.tick, (unsigned long long)s->sent,
             (unsigned long long)s->dropped, (unsigned long long)s->rejected);
}

void sim_can_close(sim_can_t *s)
{
    if (s == NULL) {
        return;
    }
    snake_socketcan_close(&s->sock);
    s->is_open = 0;
}
