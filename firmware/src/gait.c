/* SPDX-License-Identifier: MIT
 * gait.c - gait segments (13)-(14) and the built-in gaits of Section V.
 */
#include "snake/gait.h"

#include <string.h>
#include "fw_internal.h"

#define DEG(x) ((x) * (SNAKE_PI / 180.0f))

snake_status_t snake_gait_init(snake_gait_t *g, uint16_t n, const float *dx, const float *dy,
                               const float *alpha, float scale)
{
    snake_gait_t tmp;
    float sum_x = 0.0f, sum_y = 0.0f;
    uint16_t k;

    if (g == NULL || dx == NULL || dy == NULL || alpha == NULL) return SNAKE_E_NULL;
    if (!fw_finite(scale)) return SNAKE_E_NONFINITE;
    if (n < 1u || n > SNAKE_GAIT_MAX_SCPS) return SNAKE_E_RANGE;
    if (!(scale > 0.0f)) return SNAKE_E_RANGE;
    memset(&tmp, 0, sizeof tmp); /* the entries past n too: no stack bytes reach the caller */
    for (k = 0; k < n; ++k) {
        if (!fw_finite(dx[k]) || !fw_finite(dy[k]) || !fw_finite(alpha[k]))
            return SNAKE_E_NONFINITE;
        /* A curve angle of 90 deg or more turns the curve back on itself
         * relative to the SCP frame; the directional controller and the
         * virtual snake both assume the curve advances along the frame. */
        if (fabsf(alpha[k]) >= 0.5f * SNAKE_PI) return SNAKE_E_RANGE;
        tmp.dx[k] = dx[k] * scale;
        tmp.dy[k] = dy[k] * scale;
        tmp.alpha[k] = alpha[k];
        if (!fw_finite(tmp.dx[k]) || !fw_finite(tmp.dy[k])) return SNAKE_E_NONFINITE;
        sum_x += tmp.dx[k];
        sum_y += tmp.dy[k];
    }
    tmp.n = n;
    /* One cycle must move the curve forward, or the head would never leave it. */
    if (!(sum_x > 0.0f) && sum_y == 0.0f) return SNAKE_E_RANGE;

    /* Every transition of the cycle (including last -> first) must make a
     * regular Bezier segment with all frames aligned (psi constant). */
    {
        snake_scp_t prev, next;
        snake_bezier_t bz;
        snake_status_t st;
        prev.p = fw_v2(0.0f, 0.0f);
        prev.psi = 0.0f;
        prev.alpha = tmp.alpha[n - 1u];
        for (k = 0; k < n; ++k) {
            st = snake_scp_place(&prev, tmp.dx[k], tmp.dy[k], 0.0f, tmp.alpha[k], &next);
            if (st != SNAKE_OK) return st;
            st = snake_bezier_from_scps(&prev, &next, &bz);
            if (st != SNAKE_OK) return st;
            prev = next;
        }
    }
    *g = tmp;
    return SNAKE_OK;
}

snake_status_t snake_gait_lateral_undulation(snake_gait_t *g, float scale)
{
    /* (16)-(17) */
    static const float dx[4] = {1.5f, 1.5f, 1.5f, 1.5f};
    static const float dy[4] = {1.0f, 1.0f, -1.0f, -1.0f};
    const float alpha[4] = {DEG(60.0f), 0.0f, DEG(-60.0f), 0.0f};
    return snake_gait_init(g, 4u, dx, dy, alpha, scale);
}

snake_status_t snake_gait_concertina(snake_gait_t *g, float scale)
{
    /* (19)-(20); the seed's "l" in the first row of (19) is read as 1. */
    static const float dx[8] = {0.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 1.0f, 10.0f};
    static const float dy[8] = {0.0f, 1.5f, -1.5f, -1.5f, 1.5f, 1.5f, -1.5f, 0.0f};
    const float alpha[8] = {DEG(80.0f), 0.0f, DEG(-80.0f), 0.0f,
                            DEG(80.0f), 0.0f, DEG(-80.0f), 0.0f};
    return snake_gait_init(g, 8u, dx, dy, alpha, scale);
}

snake_status_t snake_gait_rolling_scps(float t, uint16_t n_links, float link_length,
                                       snake_scp_t out[3])
{
    float w, body;
    int k;
    if (out == NULL) return SNAKE_E_NULL;
    if (!fw_finite(t) || !fw_finite(link_length)) return SNAKE_E_NONFINITE;
    if (n_links < 2u || n_links > SNAKE_MAX_LINKS || !(link_length > 0.0f)) return SNAKE_E_RANGE;
    /* (21)-(22). sin(pi t / 4) is taken of t modulo its 8 s period, so a
     * controller running for days keeps full precision in the argument. */
    w = sinf(0.25f * SNAKE_PI * fmodf(t, 8.0f));
    body = (float)n_links * link_length;
    /* A body (or 2 l) beyond float: no finite SCPs; out untouched. */
    if (!fw_finite(body) || !fw_finite(2.0f * link_length)) return SNAKE_E_NONFINITE;
    for (k = 0; k < 3; ++k) out[k].psi = 0.0f;
    out[0].p = fw_v2(0.0f, 2.0f * link_length * w);
    out[1].p = fw_v2(0.5f * body, 0.0f);
    out[2].p = fw_v2(body, 2.0f * link_length * w);
    out[0].alpha = -(SNAKE_PI / 3.0f) * w;
    out[1].alpha = 0.0f;
    out[2].alpha = (SNAKE_PI / 3.0f) * w;
    return SNAKE_OK;
}

/* Serpenoid parameters: every value finite and within its documented range. */
static snake_status_t serpenoid_check(const snake_serpenoid_t *s)
{
    if (!fw_finite(s->alpha) || !fw_finite(s->omega) || !fw_finite(s->delta) ||
        !fw_finite(s->offset) || !fw_finite(s->limit))
        return SNAKE_E_NONFINITE;
    if (!(s->alpha >= 0.0f && s->alpha <= SNAKE_PI)) return SNAKE_E_RANGE;
    if (fabsf(s->delta) > SNAKE_PI || fabsf(s->offset) > SNAKE_PI) return SNAKE_E_RANGE;
    if (!(s->limit > 0.0f && s->limit <= SNAKE_PI)) return SNAKE_E_RANGE;
    return SNAKE_OK;
}

snake_status_t snake_serpenoid_init(snake_serpenoid_t *s, float alpha, float omega, float delta,
                                    float offset, float limit)
{
    snake_serpenoid_t tmp;
    snake_status_t st;

    if (s == NULL) return SNAKE_E_NULL;
    tmp.alpha = alpha;
    tmp.omega = omega;
    tmp.delta = delta;
    tmp.offset = offset;
    tmp.limit = limit;
    st = serpenoid_check(&tmp);
    if (st != SNAKE_OK) return st;
    *s = tmp;
    return SNAKE_OK;
}

snake_status_t snake_serpenoid_set_offset(snake_serpenoid_t *s, float offset)
{
    snake_serpenoid_t tmp;
    snake_status_t st;

    if (s == NULL) return SNAKE_E_NULL;
    tmp = *s;
    tmp.offset = offset;
    st = serpenoid_check(&tmp);
    if (st != SNAKE_OK) return st;
    s->offset = offset;
    return SNAKE_OK;
}

snake_status_t snake_serpenoid_refs(const snake_serpenoid_t *s, float t, uint16_t n_joints,
                                    float *phi_ref)
{
    float wt;
    uint16_t i;

    if (s == NULL || phi_ref == NULL) return SNAKE_E_NULL;
    if (!fw_finite(t)) return SNAKE_E_NONFINITE;
    if (n_joints < 1u || n_joints > SNAKE_MAX_JOINTS) return SNAKE_E_RANGE;
    if (serpenoid_check(s) != SNAKE_OK) return SNAKE_E_RANGE;
    wt = s->omega * t;
    if (!fw_finite(wt)) return SNAKE_E_NONFINITE;
    /* |wt + i delta| is finite and |alpha sin + offset| <= 2 pi: nothing below can fail. */
    for (i = 0; i < n_joints; ++i) {
        float phi = s->alpha * sinf(wt + (float)i * s->delta) + s->offset;
        if (phi > s->limit) phi = s->limit;
        if (phi < -s->limit) phi = -s->limit;
        phi_ref[i] = phi;
    }
    return SNAKE_OK;
}
