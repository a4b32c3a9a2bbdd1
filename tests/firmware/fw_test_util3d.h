/* SPDX-License-Identifier: MIT */
/* Helpers shared by the 3-D firmware Unity tests (header-only, as
 * fw_test_util.h, so they build for the Cortex-M4F target too). */
#ifndef FW_TEST_UTIL3D_H
#define FW_TEST_UTIL3D_H

#include <math.h>
#include "snake/geom3d.h"
#include "3d/fw_internal3d.h" /* fw_v3, fw_sub3, fw_norm3 */

/* A 3-D SCP with frame yaw psi = 0. */
static inline snake_scp3_t mk3(float x, float y, float z, float alpha, float beta)
{
    snake_scp3_t s;
    s.p.x = x;
    s.p.y = y;
    s.p.z = z;
    s.psi = 0.0f;
    s.alpha = alpha;
    s.beta = beta;
    return s;
}

/* |a - b| */
static inline float d3(snake_vec3_t a, snake_vec3_t b)
{
    return fw_norm3(fw_sub3(a, b));
}

#endif
