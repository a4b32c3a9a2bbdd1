/* SPDX-License-Identifier: MIT
 * adaptive_robot.c - the synthetic robot of the adaptive image's test harness
 * (adaptive_robot.h): the peg field, the contacts, the range scan, the
 * JOINT_FB and IMU frames.
 */
#include <math.h>
#include "adaptive_robot.h"
#include "synth_pegs.h"

#define CELL   SYNTH_PEG_CELL
#define R_LINK 0.03f
#define RANGE  1.0f

/* Link i (1-based) from a to b against the pegs near it: the first overlap. */
static void link_contact(snake_vec2_t a, snake_vec2_t b, uint16_t i)
{
    float s, side;
    if (!synth_link_contact(a, b, ADAPT_LINK, R_LINK, &s, &side)) return;
    adaptive_ct.link[adaptive_ct.n] = i;
    adaptive_ct.s[adaptive_ct.n] = s;
    adaptive_ct.side[adaptive_ct.n] = side;
    adaptive_ct.n++;
}

/* The world's contacts with the virtual body (o: the curve's origin). */
void robot_sense(void)
{
    const snake_vsnake_t *vs = &adaptive_env.mg.vs;
    const snake_vec2_t o = adaptive_env.mg.curve.origin;
    uint16_t i;
    adaptive_ct.n = 0u;
    for (i = 1u; i <= vs->n_links; ++i) {
        const snake_vec2_t p = {vs->point[i - 1u].x + o.x, vs->point[i - 1u].y + o.y};
        const snake_vec2_t q = {vs->point[i].x + o.x, vs->point[i].y + o.y};
        link_contact(p, q, i);
    }
}

/* The range sensor: pegs within RANGE ahead of the head, in its frame. */
void robot_scan(void)
{
    const snake_vsnake_t *vs = &adaptive_env.mg.vs;
    const snake_vec2_t o = adaptive_env.mg.curve.origin;
    const uint16_t n = vs->n_links;
    const snake_vec2_t h = {vs->point[n].x + o.x, vs->point[n].y + o.y};
    const float c_ = cosf(vs->theta[n - 1u]), s_ = sinf(vs->theta[n - 1u]);
    const int32_t ci = (int32_t)floorf(h.x / CELL), cj = (int32_t)floorf(h.y / CELL);
    const int32_t w = (int32_t)(RANGE / CELL) + 1;
    int32_t di, dj;
    adaptive_sc.n = 0u;
    for (di = -w; di <= w; ++di) {
        for (dj = -w; dj <= w; ++dj) {
            snake_vec2_t c;
            float r, f, l;
            if (!synth_peg(ci + di, cj + dj, &c, &r) || adaptive_sc.n >= ADAPT_SCAN_N) continue;
            f = (c.x - h.x) * c_ + (c.y - h.y) * s_;
            l = -(c.x - h.x) * s_ + (c.y - h.y) * c_;
            if (f > 0.0f && f * f + l * l < RANGE * RANGE) {
                adaptive_sc.fwd[adaptive_sc.n] = f;
                adaptive_sc.lat[adaptive_sc.n] = l;
                adaptive_sc.r[adaptive_sc.n] = r;
                adaptive_sc.n++;
            }
        }
    }
}

uint32_t robot_frames(uint32_t k)
{
    const snake_can_cfg_t c = {SNAKE_CAN_DEFAULT_BASE_ID, ADAPT_NJ};
    const snake_vsnake_t *vs = &adaptive_env.mg.vs;
    snake_can_imu_t imu;
    uint32_t m = 0u;
    snake_canfd_frame_t f;
    uint16_t i;
    for (i = 0u; i < ADAPT_NJ; ++i) {
        snake_can_fb_t fb;
        fb.joint = (uint8_t)(i + 1u);
        fb.phi = adaptive_cn.last_ref[i];
        fb.phi_dot = 0.0f;
        fb.torque = 0.0f;
        fb.state = 0u;
        fb.no_ref = k == 1u;
        fb.counter = (uint8_t)(k % 16u);
        fb.ref_seq = (uint8_t)(k - 1u);
        if (snake_can_encode_fb(&c, &fb, &f) == SNAKE_OK &&
            snake_canfd_to_classic(&f, &adaptive_frames.rx[m]) == SNAKE_OK) {
            m++;
        }
    }
    imu.yaw = vs->n_links == ADAPT_NL ? vs->theta[ADAPT_NL - 1u] : 0.0f;
    imu.yaw_rate = 0.0f;
    imu.counter = (uint8_t)k;
    imu.valid = 1u;
    if (snake_can_encode_imu(&c, &imu, &f) == SNAKE_OK &&
        snake_canfd_to_classic(&f, &adaptive_frames.rx[m]) == SNAKE_OK)
        m++;
    return m;
}
