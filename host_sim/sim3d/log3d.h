/* SPDX-License-Identifier: MIT
 * log3d.h - snakesim3d's CSV: one row per control tick, the state at t and
 * the references applied over the tick that ends at t. Columns (N links,
 * link 1 = tail, joints 1..N-1): t, px, py, pz (centre of mass), heading,
 * x_i, y_i, z_i (link centres), yaw_ref_i, pitch_ref_i, yaw_i, pitch_i,
 * roll_mid (SI units, rad).
 *
 * Written all or nothing through host_sim/common/sim_out.h: a temporary
 * file beside the target, renamed onto it at the end; a device or FIFO is
 * written directly; a symlink's target is written and the link stays.
 */
#ifndef SNAKE_LOG3D_H
#define SNAKE_LOG3D_H

#include <stddef.h>

#include "robot3d.h"
#include "sim_out.h"

typedef struct {
    sim_out_t csv; /* .f NULL when off */
} snake3d_log_t;

/* Opens path (NULL: no CSV; lg is zeroed) and writes the header for n
 * links. 0; -1 with "cannot write 'PATH': REASON" in err[errlen]. */
int snake3d_log_open(snake3d_log_t *lg, const char *path, int n, char *err, size_t errlen);

/* The row of time t (no-op without a CSV). */
void snake3d_log_row(snake3d_log_t *lg, const snake3d_robot_t *r, const mjData *d, double t,
                     double heading, const float *yaw_ref, const float *pitch_ref);

/* 1 once a write has failed (the run stops), with "writing 'PATH' failed:
 * REASON" in err[errlen]; else 0. */
int snake3d_log_failed(const snake3d_log_t *lg, char *err, size_t errlen);

/* Finishes the file and renames it onto its name. 0 (also without a CSV);
 * -1 with "writing 'PATH' failed: REASON" in err[errlen], the temporary
 * file removed. */
int snake3d_log_close(snake3d_log_t *lg, char *err, size_t errlen);

/* Closes the file and removes its temporary file (the target is left as it
 * was). Idempotent. */
void snake3d_log_abort(snake3d_log_t *lg);

#endif /* SNAKE_LOG3D_H */
