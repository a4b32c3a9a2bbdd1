/* SPDX-License-Identifier: MIT
 * steer3d.c - the conical rolling arc and the heading PI controller
 * (steer3d.h).
 */
#include "snake/steer3d.h"

#include "fw_internal3d.h"

snake_status_t snake_cone3_default(snake_cone3_t *p)
{
    if (p == NULL) return SNAKE_E_NULL;
    p->angle = SNAKE_PI / 3.0f;
    p->omega = 0.25f * SNAKE_PI;
    p->cone = 0.0f;
    return SNAKE_OK;
}

/* The body's half length plus half a link (the sampled half range) and
 * kappa0; no checks. */
static void cone_geometry(uint16_t n_links, float link_length, float angle, float *half,
                          float *sig_e, float *kappa0)
{
    *half = 0.5f * (float)n_links * link_length;
    *sig_e = *half + 0.5f * link_length;
    *kappa0 = angle / *half;
}

static snake_status_t check_body(uint16_t n_links, float link_length, float angle)
{
    if (!fw_finite(link_length) || !fw_finite(angle)) return SNAKE_E_NONFINITE;
    if (n_links < 2u || n_links > SNAKE_MAX_LINKS || !(link_length > 0.0f)) return SNAKE_E_RANGE;
    if (!(angle > 0.0f) || !(angle < 0.5f * SNAKE_PI)) return SNAKE_E_RANGE;
    return SNAKE_OK;
}

snake_status_t snake_cone3_max(uint16_t n_links, float link_length, float angle, float *max)
{
    float half, sig_e, k0, c;
    snake_status_t st;
    if (max == NULL) return SNAKE_E_NULL;
    st = check_body(n_links, link_length, angle);
    if (st != SNAKE_OK) return st;
    cone_geometry(n_links, link_length, angle, &half, &sig_e, &k0);
    /* |theta(sig_e)| = k0 (sig_e + |cone| sig_e^2 / L) < SNAKE_CONE3_MAX_END */
    c = (SNAKE_CONE3_MAX_END / k0 - sig_e) * (2.0f * half) / (sig_e * sig_e);
    if (!(c > 0.0f) || !fw_finite(c)) return SNAKE_E_RANGE;
    *max = c < 1.0f ? c : 1.0f;
    return SNAKE_OK;
}

static float cone_theta(float sig, float k0, float cone, float body)
{
    return -k0 * (sig + cone * sig * sig / body);
}

snake_status_t snake_gait3_cone_scps(float t, uint16_t n_links, float link_length,
                                     const snake_cone3_t *p, snake_scp3_t out[SNAKE_CONE3_SCPS])
{
    static const float gx[5] = FW_GL5_NODES;
    static const float gw[5] = FW_GL5_WEIGHTS;
    snake_scp3_t tmp[SNAKE_CONE3_SCPS];
    float half, sig_e, k0, cmax, ph, sp, cp, h, u, w;
    snake_status_t st;
    uint16_t k, q, mid = SNAKE_CONE3_SCPS / 2u;
    int side;
    if (p == NULL || out == NULL) return SNAKE_E_NULL;
    if (!fw_finite(t) || !fw_finite(p->omega) || !fw_finite(p->cone)) return SNAKE_E_NONFINITE;
    st = snake_cone3_max(n_links, link_length, p->angle, &cmax);
    if (st != SNAKE_OK) return st;
    if (!(p->omega != 0.0f) || !(fabsf(p->cone) <= cmax)) return SNAKE_E_RANGE;
    cone_geometry(n_links, link_length, p->angle, &half, &sig_e, &k0);
    ph = p->omega * fmodf(t, 2.0f * SNAKE_PI / fabsf(p->omega));
    sp = sinf(ph);
    cp = cosf(ph);
    h = sig_e / (float)mid; /* sigma step between SCPs */
    /* Integrate outwards from the middle on each side, one span at a time. */
    for (side = -1; side <= 1; side += 2) {
        u = 0.0f;
        w = 0.0f;
        for (k = 0; k <= mid; ++k) {
            const float sig = (float)side * h * (float)k;
            const float th = cone_theta(sig, k0, p->cone, 2.0f * half);
            const uint16_t idx = (uint16_t)((int)mid + side * (int)k);
            if (k > 0u) {
                const float a = sig - (float)side * h, c0 = 0.5f * (a + sig), r = 0.5f * (sig - a);
                for (q = 0; q < 5u; ++q) {
                    const float thq = cone_theta(c0 + r * gx[q], k0, p->cone, 2.0f * half);
                    u += gw[q] * r * cosf(thq);
                    w -= gw[q] * r * sinf(thq);
                }
            }
            st =
                snake_scp3_from_tangent(fw_v3(half + u, w * sp, w * cp),
                                        fw_v3(cosf(th), -sinf(th) * sp, -sinf(th) * cp), &tmp[idx]);
            if (st != SNAKE_OK) return st;
        }
    }
    for (k = 0; k < SNAKE_CONE3_SCPS; ++k) out[k] = tmp[k];
    return SNAKE_OK;
}

snake_status_t snake_hdg_pi_init(snake_hdg_pi_t *c, float kp, float ki, float u_max)
{
    if (c == NULL) return SNAKE_E_NULL;
    if (!fw_finite(kp) || !fw_finite(ki) || !fw_finite(u_max)) return SNAKE_E_NONFINITE;
    if (kp < 0.0f || ki < 0.0f || kp > 1e6f || ki > 1e6f || !(u_max > 0.0f) || u_max > 1e6f)
        return SNAKE_E_RANGE;
    c->kp = kp;
    c->ki = ki;
    c->u_max = u_max;
    c->integral = 0.0f;
    c->u = 0.0f;
    return SNAKE_OK;
}

snake_status_t snake_hdg_pi_step(snake_hdg_pi_t *c, float dt, float yaw, float ref, float *u)
{
    float e, i_new, raw, out;
    if (c == NULL || u == NULL) return SNAKE_E_NULL;
    if (!fw_finite(dt) || !fw_finite(yaw) || !fw_finite(ref)) return SNAKE_E_NONFINITE;
    if (!(dt > 0.0f) || dt > 1.0f || fabsf(yaw) > 1e4f || fabsf(ref) > 1e4f) return SNAKE_E_RANGE;
    e = fmodf(ref - yaw, 2.0f * SNAKE_PI); /* wrap to (-pi, pi] */
    if (e > SNAKE_PI) e -= 2.0f * SNAKE_PI;
    if (e <= -SNAKE_PI) e += 2.0f * SNAKE_PI;
    raw = c->kp * e + c->ki * c->integral;
    /* conditional integration: hold I while saturated and e pushes further */
    i_new = c->integral;
    if (!((raw >= c->u_max && e > 0.0f) || (raw <= -c->u_max && e < 0.0f))) i_new += e * dt;
    if (!fw_finite(i_new) || fabsf(c->ki * i_new) > 1e6f) i_new = c->integral;
    raw = c->kp * e + c->ki * i_new;
    out = raw > c->u_max ? c->u_max : (raw < -c->u_max ? -c->u_max : raw);
    if (!fw_finite(out)) return SNAKE_E_NONFINITE; /* only kp e can overflow: kp, e finite */
    c->integral = i_new;
    c->u = out;
    *u = out;
    return SNAKE_OK;
}
