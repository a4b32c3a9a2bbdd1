/*
 * demo_scenario.h - the demo's control loop body, shared word for word by
 * the target image (demo_main.c, SysTick-driven under QEMU) and its host
 * twin (tests/target/host_frames.c), so that both produce the same frames.
 *
 * Scenario: lateral undulation (snake_gait_lateral_undulation) for N links
 * of 0.2 m, the paper's default motion generator configuration, open loop
 * (theta_bar = theta_ref = 0), 100 Hz. Tick k = 1, 2, ... happens at
 * t = k * 10 ms and sends:
 *   - the JOINT_REF frames of that tick's references, Seq = k mod 256;
 *   - STATUS every 10th tick (k % 10 == 0), HEARTBEAT half way between
 *     (k % 10 == 5), as the DBC's comments describe.
 * Everything is in the caller-owned demo_scenario_t: no statics, no heap.
 */
#ifndef SNAKE_M4F_DEMO_SCENARIO_H
#define SNAKE_M4F_DEMO_SCENARIO_H

#include <stdint.h>
#include "snake/can_msg.h"
#include "snake/can_port.h"
#include "snake/motion.h"

#ifdef __cplusplus
extern "C" {
#endif

#define DEMO_LINK_LENGTH 0.2f
#define DEMO_DT 0.01f
#define DEMO_PERIOD_US 10000u

typedef struct {
    snake_mg_t mg;
    snake_can_cfg_t can;
    snake_can_tx_stats_t tx;
    uint16_t n_links;
    uint32_t tick;                       /* ticks done */
    uint8_t hb_counter;
    snake_status_t last_step;            /* status of the last snake_mg_step */
    snake_status_t last_send;            /* status of the last send */
    uint32_t step_errors;                /* ticks whose step failed */
    float phi_ref[SNAKE_MAX_JOINTS];
} demo_scenario_t;

/* n_links in [2, min(SNAKE_MAX_LINKS, 64)]. */
snake_status_t demo_scenario_init(demo_scenario_t *d, uint16_t n_links);

/* The controller half of tick d->tick + 1: snake_mg_step into d->phi_ref. */
snake_status_t demo_scenario_step(demo_scenario_t *d);

/* The CAN half: encode this tick's frames and hand them to the port; then
 * count the tick as done. */
snake_status_t demo_scenario_send(demo_scenario_t *d, const snake_can_port_t *port);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_M4F_DEMO_SCENARIO_H */
