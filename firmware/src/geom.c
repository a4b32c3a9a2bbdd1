/* SPDX-License-Identifier: MIT
 * geom.c - SCPs and quadratic Bezier segments, (5)-(11).
 */
#include "snake/geom.h"
#include "fw_internal.h"

/* Tangents whose cross product is below this are treated as parallel.
 * Unit vectors: this is |sin| of the angle between them, ~0.006 deg. */
#define PARALLEL_EPS 1e-4f
/* How far behind P_i (or beyond P_{i+1}) the tangent crossing may lie,
 * relative to |P_{i+1} - P_i|, before the segment is called singular. */
#define BEHIND_EPS 1e-5f

snake_status_t snake_scp_check(const snake_scp_t *scp)
{
    if (scp == NULL) return SNAKE_E_NULL;
    if (!fw_finite2(scp->p) || !fw_finite(scp->psi) || !fw_finite(scp->alpha)) {
        return SNAKE_E_NONFINITE;
    }
    return SNAKE_OK;
}

float snake_wrap_angle(float a)
{
    if (!fw_finite(a)) return a;
    /* One fmod handles any magnitude; the branches fix the half-open end. */
    a = fmodf(a + SNAKE_PI, SNAKE_TWO_PI);
    if (a <= 0.0f) a += SNAKE_TWO_PI;
    return a - SNAKE_PI;
}

snake_status_t snake_scp_place(const snake_scp_t *prev, float dx, float dy, float psi, float alpha,
                               snake_scp_t *out)
{
    snake_status_t st;
    snake_scp_t next;
    float c, s;

    if (out == NULL) return SNAKE_E_NULL;
    st = snake_scp_check(prev);
    if (st != SNAKE_OK) return st;
    if (!fw_finite(dx) || !fw_finite(dy) || !fw_finite(psi) || !fw_finite(alpha)) {
        return SNAKE_E_NONFINITE;
    }
    /* (5)-(6): Delta is expressed in the frame of the previous SCP. */
    c = cosf(prev->psi);
    s = sinf(prev->psi);
    next.p.x = prev->p.x + c * dx - s * dy;
    next.p.y = prev->p.y + s * dx + c * dy;
    next.psi = psi;
    next.alpha = alpha;
    if (!fw_finite2(next.p)) return SNAKE_E_NONFINITE; /* overflow */
    *out = next;
    return SNAKE_OK;
}

/* B(s) and B'(s) are finite on [0, 1] if |p0| + |b| + 2 |a| is, per axis
 * (the polynomial form of fw_bezier_poly bounds both by it, term by term as
 * they are evaluated). One sum of both axes: a NaN or infinite control
 * point makes it non-finite too, and no term is negative. */
int fw_bezier_bounded(const snake_bezier_t *bz)
{
    snake_vec2_t a, b;
    fw_bezier_poly(bz, &a, &b);
    return fw_finite(fabsf(bz->p0.x) + fabsf(b.x) + 2.0f * fabsf(a.x) + fabsf(bz->p0.y) +
                     fabsf(b.y) + 2.0f * fabsf(a.y));
}

/* Hand out a made segment unless B would overflow float. */
static snake_status_t bezier_out(const snake_bezier_t *bz, snake_bezier_t *out)
{
    if (!fw_bezier_bounded(bz)) return SNAKE_E_NONFINITE;
    *out = *bz;
    return SNAKE_OK;
}

snake_status_t snake_bezier_from_scps(const snake_scp_t *a, const snake_scp_t *b,
                                      snake_bezier_t *out)
{
    snake_status_t st;
    snake_vec2_t ta, tb, d;
    float den, len;
    snake_bezier_t bz;

    if (out == NULL) return SNAKE_E_NULL;
    st = snake_scp_check(a);
    if (st != SNAKE_OK) return st;
    st = snake_scp_check(b);
    if (st != SNAKE_OK) return st;

    if (!fw_finite(a->psi + a->alpha) || !fw_finite(b->psi + b->alpha)) return SNAKE_E_NONFINITE;
    ta = fw_dir(a->psi + a->alpha);
    tb = fw_dir(b->psi + b->alpha);
    d = fw_sub(b->p, a->p);
    len = fw_norm(d);
    if (!fw_finite(len)) return SNAKE_E_NONFINITE;

    bz.p0 = a->p;
    bz.p2 = b->p;
    if (len == 0.0f) {
        /* Zero-length segment: legal (concertina starts with one); the
         * segment is a single point and has no tangent of its own. */
        bz.p1 = a->p;
        return bezier_out(&bz, out);
    }

    den = fw_cross(ta, tb);
    if (fabsf(den) < PARALLEL_EPS) {
        /* Parallel tangents: fine only if both lie along d (coincident),
         * pointing from P_i towards P_{i+1}. */
        if (fabsf(fw_cross(d, ta)) <= PARALLEL_EPS * len && fw_dot(d, ta) > 0.0f &&
            fw_dot(ta, tb) > 0.0f) {
            bz.p1 = fw_scale(fw_add(a->p, b->p), 0.5f);
            return bezier_out(&bz, out);
        }
        return SNAKE_E_SINGULAR;
    }

    {
        /* Crossing of P_i + sa ta and P_{i+1} + sb tb by cross products, so a
         * vertical tangent needs no special case (cf. the tan() form (10)). */
        const float sa = fw_cross(d, tb) / den;
        const float sb = fw_cross(d, ta) / den;
        /* The crossing must lie ahead of P_i and behind P_{i+1}; otherwise the
         * curve would leave an SCP against its tangent. */
        if (sa < -BEHIND_EPS * len || sb > BEHIND_EPS * len) return SNAKE_E_SINGULAR;
        bz.p1 = fw_add(a->p, fw_scale(ta, sa));
        if (!fw_finite2(bz.p1)) return SNAKE_E_SINGULAR;
    }
    return bezier_out(&bz, out);
}

static snake_status_t check_s(const snake_bezier_t *b, float s, float *clamped)
{
    if (b == NULL) return SNAKE_E_NULL;
    if (!fw_finite(s) || !fw_bezier_bounded(b)) return SNAKE_E_NONFINITE;
    return fw_param_clamp(s, clamped);
}

snake_status_t snake_bezier_eval(const snake_bezier_t *b, float s, snake_vec2_t *point)
{
    float sc;
    snake_status_t st = check_s(b, s, &sc);
    if (st != SNAKE_OK) return st;
    if (point == NULL) return SNAKE_E_NULL;
    *point = fw_bezier_at(b, sc);
    return SNAKE_OK;
}

snake_status_t snake_bezier_deriv(const snake_bezier_t *b, float s, snake_vec2_t *deriv)
{
    float sc;
    snake_status_t st = check_s(b, s, &sc);
    if (st != SNAKE_OK) return st;
    if (deriv == NULL) return SNAKE_E_NULL;
    *deriv = fw_bezier_d_at(b, sc);
    return SNAKE_OK;
}

snake_status_t snake_bezier_tangent_angle(const snake_bezier_t *b, float s, float *angle)
{
    snake_vec2_t d;
    snake_status_t st = snake_bezier_deriv(b, s, &d);
    if (st != SNAKE_OK) return st;
    if (angle == NULL) return SNAKE_E_NULL;
    if (d.x == 0.0f && d.y == 0.0f) return SNAKE_E_SINGULAR;
    *angle = atan2f(d.y, d.x);
    return SNAKE_OK;
}

/* 5-point Gauss-Legendre on [s0, s1]: |B'| is the square root of a quadratic,
 * smooth away from a cusp; 5 nodes integrate it to ~1e-7 relative on the
 * gaits used here (checked against a fine trapezoid sum in the tests). */
float fw_bezier_arc(const snake_bezier_t *bz, float s0, float s1)
{
    static const float node[5] = FW_GL5_NODES;
    static const float weight[5] = FW_GL5_WEIGHTS;
    const float half = 0.5f * (s1 - s0);
    const float mid = 0.5f * (s1 + s0);
    float sum = 0.0f;
    int k;
    for (k = 0; k < 5; ++k) {
        sum += weight[k] * fw_norm(fw_bezier_d_at(bz, mid + half * node[k]));
    }
    return sum * half;
}

snake_status_t snake_bezier_arc_length(const snake_bezier_t *b, float s0, float s1, float *length)
{
    float c0, c1, len;
    snake_status_t st = check_s(b, s0, &c0);
    if (st != SNAKE_OK) return st;
    st = check_s(b, s1, &c1);
    if (st != SNAKE_OK) return st;
    if (length == NULL) return SNAKE_E_NULL;
    if (c1 < c0) return SNAKE_E_RANGE;
    len = fw_bezier_arc(b, c0, c1);
    if (!fw_finite(len)) return SNAKE_E_NONFINITE; /* |B'|^2 overflowed */
    *length = len;
    return SNAKE_OK;
}
