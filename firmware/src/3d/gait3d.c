/* SPDX-License-Identifier: MIT
 * gait3d.c - 3-D gait segments, sidewinding and 3-D lateral rolling.
 */
#include "snake/gait3d.h"

#include <string.h>
#include "fw_internal3d.h"

#define DEG(x) ((x) * (SNAKE_PI / 180.0f))

/* Every transition of the cycle (last -> first included) must make a
 * segment, all frames aligned (psi = 0), as snake_gait_init checks the
 * planar ones: with dz = beta = 0 the same planar segments, so a gait the
 * planar library refuses as singular is refused here too. */
static snake_status_t check_transitions(const snake_gait3_t *g)
{
    snake_scp3_t prev, next;
    snake_seg3_t seg;
    snake_status_t st;
    uint16_t k;
    prev.p = fw_v3(0.0f, 0.0f, 0.0f);
    prev.psi = 0.0f;
    prev.alpha = g->alpha[g->n - 1u];
    prev.beta = g->beta[g->n - 1u];
    for (k = 0; k < g->n; ++k) {
        st = snake_scp3_place(&prev, g->dx[k], g->dy[k], g->dz[k], 0.0f, g->alpha[k], g->beta[k],
                              &next);
        if (st == SNAKE_OK) st = snake_seg3_from_scps(&prev, &next, &seg);
        if (st != SNAKE_OK) return st;
        prev = next;
    }
    return SNAKE_OK;
}

snake_status_t snake_gait3_init(snake_gait3_t *g, uint16_t n, const float *dx, const float *dy,
                                const float *dz, const float *alpha, const float *beta, float scale)
{
    snake_gait3_t tmp;
    snake_status_t st;
    uint16_t k;
    float sx = 0.0f, sy = 0.0f;
    if (g == NULL || dx == NULL || dy == NULL || dz == NULL || alpha == NULL || beta == NULL) {
        return SNAKE_E_NULL;
    }
    if (!fw_finite(scale)) return SNAKE_E_NONFINITE;
    if (n < 1u || n > SNAKE_GAIT_MAX_SCPS || !(scale > 0.0f)) return SNAKE_E_RANGE;
    memset(&tmp, 0, sizeof tmp); /* the entries past n too: no stack bytes reach the caller */
    for (k = 0; k < n; ++k) {
        if (!fw_finite(dx[k]) || !fw_finite(dy[k]) || !fw_finite(dz[k]) || !fw_finite(alpha[k]) ||
            !fw_finite(beta[k])) {
            return SNAKE_E_NONFINITE;
        }
        if (!(fabsf(alpha[k]) < 0.5f * SNAKE_PI) || !(fabsf(beta[k]) < 0.5f * SNAKE_PI))
            return SNAKE_E_RANGE;
        sx += dx[k];
        sy += dy[k];
        tmp.dx[k] = dx[k] * scale;
        tmp.dy[k] = dy[k] * scale;
        tmp.dz[k] = dz[k] * scale;
        tmp.alpha[k] = alpha[k];
        tmp.beta[k] = beta[k];
        if (!fw_finite(tmp.dx[k]) || !fw_finite(tmp.dy[k]) || !fw_finite(tmp.dz[k]))
            return SNAKE_E_NONFINITE;
    }
    if (sx == 0.0f && sy == 0.0f) return SNAKE_E_RANGE;
    tmp.n = n;
    st = check_transitions(&tmp);
    if (st != SNAKE_OK) return st;
    *g = tmp;
    return SNAKE_OK;
}

snake_status_t snake_gait3_from_planar(snake_gait3_t *g, const snake_gait_t *planar)
{
    snake_gait3_t tmp;
    snake_status_t st;
    uint16_t k;
    if (g == NULL || planar == NULL) return SNAKE_E_NULL;
    if (planar->n < 1u || planar->n > SNAKE_GAIT_MAX_SCPS) return SNAKE_E_RANGE;
    memset(&tmp, 0, sizeof tmp);
    for (k = 0; k < planar->n; ++k) {
        if (!fw_finite(planar->dx[k]) || !fw_finite(planar->dy[k]) ||
            !fw_finite(planar->alpha[k])) {
            return SNAKE_E_NONFINITE;
        }
        tmp.dx[k] = planar->dx[k];
        tmp.dy[k] = planar->dy[k];
        tmp.alpha[k] = planar->alpha[k];
    }
    tmp.n = planar->n;
    st = check_transitions(&tmp);
    if (st != SNAKE_OK) return st;
    *g = tmp;
    return SNAKE_OK;
}

snake_status_t snake_gait3_sidewinding(snake_gait3_t *g, float scale, float lift, float beta_max)
{
    static const float dx[4] = {1.5f, 1.5f, 1.5f, 1.5f};
    static const float dy[4] = {1.0f, 1.0f, -1.0f, -1.0f};
    const float alpha[4] = {DEG(60.0f), 0.0f, DEG(-60.0f), 0.0f};
    float dz[4], beta[4];
    if (g == NULL) return SNAKE_E_NULL;
    if (!fw_finite(lift) || !fw_finite(beta_max)) return SNAKE_E_NONFINITE;
    if (lift < 0.0f || lift > 4.0f || beta_max < 0.0f || !(beta_max < 0.5f * SNAKE_PI))
        return SNAKE_E_RANGE;
    /* SCP k sits at phase (k + 1) pi / 2 of the horizontal wave y = 1 - cos;
     * the vertical wave is z = lift sin(phase), slope ~ cos(phase). */
    dz[0] = lift;
    dz[1] = -lift;
    dz[2] = -lift;
    dz[3] = lift;
    beta[0] = 0.0f;
    beta[1] = -beta_max;
    beta[2] = 0.0f;
    beta[3] = beta_max;
    return snake_gait3_init(g, 4u, dx, dy, dz, alpha, beta, scale);
}

snake_status_t snake_roll3_default(snake_roll3_t *p, float link_length)
{
    if (p == NULL) return SNAKE_E_NULL;
    if (!fw_finite(link_length)) return SNAKE_E_NONFINITE;
    if (!(link_length > 0.0f)) return SNAKE_E_RANGE;
    p->amp = 2.0f * link_length;
    p->angle = SNAKE_PI / 3.0f;
    p->omega = 0.25f * SNAKE_PI;
    p->vertical = 1.0f;
    p->steer = 0.0f;
    p->twist = 0.0f;
    return SNAKE_OK;
}

static snake_status_t check_roll(const snake_roll3_t *p)
{
    if (p == NULL) return SNAKE_E_NULL;
    if (!fw_finite(p->amp) || !fw_finite(p->angle) || !fw_finite(p->omega) ||
        !fw_finite(p->vertical) || !fw_finite(p->steer) || !fw_finite(p->twist)) {
        return SNAKE_E_NONFINITE;
    }
    if (!(p->amp > 0.0f) || p->angle < 0.0f || !(p->angle < 0.5f * SNAKE_PI)) return SNAKE_E_RANGE;
    if (p->vertical < 0.0f || p->vertical > 1.0f || !(fabsf(p->steer) < 1.0f)) return SNAKE_E_RANGE;
    if (!(fabsf(p->twist) <= 0.5f * SNAKE_PI)) return SNAKE_E_RANGE;
    /* the end tangents must stay short of vertical at the largest end */
    if (!(p->angle * (1.0f + fabsf(p->steer)) < 0.5f * SNAKE_PI)) return SNAKE_E_RANGE;
    return SNAKE_OK;
}

/* An end SCP at base + o, its tangent tilted by gamma towards (-side) or
 * away from (+side) the axis in the plane through the axis and o. */
static snake_status_t end_scp(float base_x, snake_vec3_t o, float gamma, float side,
                              snake_scp3_t *out)
{
    const float n = sqrtf(o.y * o.y + o.z * o.z);
    snake_vec3_t t = fw_v3(cosf(gamma), 0.0f, 0.0f);
    if (n > 0.0f) {
        const float k = side * sinf(gamma) / n;
        t.y = k * o.y;
        t.z = k * o.z;
    }
    return snake_scp3_from_tangent(fw_v3(base_x + o.x, o.y, o.z), t, out);
}

snake_status_t snake_gait3_rolling_scps(float t, uint16_t n_links, float link_length,
                                        const snake_roll3_t *p, snake_scp3_t out[3])
{
    snake_status_t st;
    float ph, s, c, body, a_t, a_h;
    snake_vec3_t o_t, o_h;
    snake_scp3_t tmp[3];
    if (out == NULL) return SNAKE_E_NULL;
    st = check_roll(p);
    if (st != SNAKE_OK) return st;
    if (!fw_finite(t) || !fw_finite(link_length)) return SNAKE_E_NONFINITE;
    if (n_links < 2u || n_links > SNAKE_MAX_LINKS || !(link_length > 0.0f) || !(p->omega != 0.0f)) {
        return SNAKE_E_RANGE;
    }
    /* the phase of t modulo one period keeps its precision for long runs */
    ph = p->omega * fmodf(t, 2.0f * SNAKE_PI / fabsf(p->omega));
    s = sinf(ph);
    c = cosf(ph);
    body = (float)n_links * link_length;
    a_t = p->amp * (1.0f - p->steer);
    a_h = p->amp * (1.0f + p->steer);
    o_t = fw_v3(0.0f, a_t * s, p->vertical * a_t * c);
    o_h = fw_v3(0.0f, a_h * s, p->vertical * a_h * c);
    if (p->twist != 0.0f) {
        const float sh = sinf(ph + p->twist), ch = cosf(ph + p->twist);
        o_h = fw_v3(0.0f, a_h * sh, p->vertical * a_h * ch);
    }
    st = end_scp(0.0f, o_t, p->angle * sqrtf(o_t.y * o_t.y + o_t.z * o_t.z) / p->amp, -1.0f,
                 &tmp[0]);
    if (st == SNAKE_OK)
        st = end_scp(body, o_h, p->angle * sqrtf(o_h.y * o_h.y + o_h.z * o_h.z) / p->amp, 1.0f,
                     &tmp[2]);
    if (st != SNAKE_OK) return st;
    tmp[1].p = fw_v3(0.5f * body, 0.0f, 0.0f);
    tmp[1].psi = 0.0f;
    tmp[1].alpha = 0.0f;
    tmp[1].beta = 0.0f;
    out[0] = tmp[0];
    out[1] = tmp[1];
    out[2] = tmp[2];
    return SNAKE_OK;
}
