/* SPDX-License-Identifier: MIT
 * vsnake_internal.h - the virtual snake's root finder, not part of the
 * public API (snake/vsnake.h); declared here so tests/firmware/test_vsnake.c
 * can test it directly.
 */
#ifndef SNAKE_VSNAKE_INTERNAL_H
#define SNAKE_VSNAKE_INTERNAL_H

#include "snake/curve.h"
#include "snake/status.h"

/*
 * The largest s in [s_lo, s_from) (backwards, dir < 0) or the smallest s in
 * (s_from, s_hi] (forwards, dir > 0), s_lo = 0 and s_hi = count - 1, with
 * |S(s) - centre| = radius (m, > 0). SNAKE_E_NOT_FOUND if the curve does not
 * reach that far; SNAKE_E_NULL; SNAKE_E_NONFINITE for a NaN/inf input;
 * SNAKE_E_EMPTY for a curve of fewer than 2 SCPs; SNAKE_E_RANGE for radius
 * <= 0, dir == 0, s_from outside the curve or a corrupted curve. *s_out
 * untouched on failure.
 */
snake_status_t snake_vsnake_chord_search(const snake_curve_t *c, snake_vec2_t centre, float radius,
                                         float s_from, int dir, float *s_out);

#endif /* SNAKE_VSNAKE_INTERNAL_H */
