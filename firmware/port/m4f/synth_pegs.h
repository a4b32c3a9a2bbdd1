/* SPDX-License-Identifier: MIT
 * synth_pegs.h - the synthetic peg field of the M4F harnesses (the adaptive
 * image's robot, apps/m4f_adaptive/adaptive_robot.c, and the generator's
 * tick benchmark, bench/target/m4f_env_tick.c): about 8 pegs per m^2, one
 * per SYNTH_PEG_CELL-m grid cell, jittered, radius 0.03 to 0.07 m, from
 * x = -1.5 m on. Test harness, not controller code.
 */
#ifndef SNAKE_M4F_SYNTH_PEGS_H
#define SNAKE_M4F_SYNTH_PEGS_H

#include <math.h>
#include <stdint.h>
#include "snake/geom.h"

#define SYNTH_PEG_CELL 0.354f

/* The peg of grid cell (i, j): a hash of the cell picks its jitter and
 * radius; 0 where the field does not extend (x < -1.5 m). */
static inline int synth_peg(int32_t i, int32_t j, snake_vec2_t *c, float *r)
{
    uint32_t h = (uint32_t)i * 73856093u ^ (uint32_t)j * 19349663u;
    h ^= h >> 13;
    h *= 0x5bd1e995u;
    h ^= h >> 15;
    c->x = ((float)i + 0.2f + 0.6f * (float)(h & 0xFFu) / 255.0f) * SYNTH_PEG_CELL;
    c->y = ((float)j + 0.2f + 0.6f * (float)((h >> 8) & 0xFFu) / 255.0f) * SYNTH_PEG_CELL;
    *r = 0.03f + 0.04f * (float)((h >> 16) & 0xFFu) / 255.0f;
    return c->x > -1.5f;
}

/* The link of length len from a to b (capsule radius r_link) against the
 * pegs of the 3 x 3 cells about its middle: 1 at the first overlap, with
 * *s the closest point's arc position from the middle and *side the peg's
 * side (+1 left of a -> b, -1 right); 0 if it touches none. */
static inline int synth_link_contact(snake_vec2_t a, snake_vec2_t b, float len, float r_link,
                                     float *s, float *side)
{
    const snake_vec2_t m = {0.5f * (a.x + b.x), 0.5f * (a.y + b.y)};
    const float tx = (b.x - a.x) / len, ty = (b.y - a.y) / len;
    const int32_t ci = (int32_t)floorf(m.x / SYNTH_PEG_CELL),
                  cj = (int32_t)floorf(m.y / SYNTH_PEG_CELL);
    int32_t di, dj;
    for (di = -1; di <= 1; ++di) {
        for (dj = -1; dj <= 1; ++dj) {
            snake_vec2_t c;
            float r, u, dx, dy;
            if (!synth_peg(ci + di, cj + dj, &c, &r)) continue;
            u = (c.x - m.x) * tx + (c.y - m.y) * ty;
            u = u > 0.5f * len ? 0.5f * len : (u < -0.5f * len ? -0.5f * len : u);
            dx = c.x - (m.x + u * tx);
            dy = c.y - (m.y + u * ty);
            if (dx * dx + dy * dy < (r + r_link) * (r + r_link)) {
                *s = u;
                *side = (tx * dy - ty * dx) > 0.0f ? 1.0f : -1.0f;
                return 1;
            }
        }
    }
    return 0;
}

#endif
