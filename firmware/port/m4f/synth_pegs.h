/* SPDX-License-Identifier: MIT
 * synth_pegs.h - the synthetic peg field of the M4F harnesses (the adaptive
 * image's robot, apps/m4f_adaptive/adaptive_robot.c, and the generator's
 * tick benchmark, bench/target/m4f_env_tick.c): about 8 pegs per m^2, one
 * per SYNTH_PEG_CELL-m grid cell, jittered, radius 0.03 to 0.07 m, from
 * x = -1.5 m on. Test harness, not controller code.
 */
#ifndef SNAKE_M4F_SYNTH_PEGS_H
#define SNAKE_M4F_SYNTH_PEGS_H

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

#endif
