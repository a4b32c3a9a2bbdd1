/* SPDX-License-Identifier: MIT
 * geom3d.c - 3-D SCPs and cubic segments (see geom3d.h for the construction).
 */
#include "snake/geom3d.h"
#include "fw_internal3d.h"

/* |t_a x t_b|^2 below this: the tangent lines are treated as parallel. */
#define PARALLEL_EPS2 1e-8f
/* Closest points further than this many chord lengths out: fall back. */
#define FAR_FACTOR 8.0f

snake_status_t snake_scp3_check(const snake_scp3_t *scp)
{
    if (scp == NULL) return SNAKE_E_NULL;
    if (!fw_finite3(scp->p) || !fw_finite(scp->psi) || !fw_finite(scp->alpha) ||
        !fw_finite(scp->beta)) {
        return SNAKE_E_NONFINITE;
    }
    if (!(fabsf(scp->beta) < 0.5f * SNAKE_PI)) return SNAKE_E_RANGE;
    return SNAKE_OK;
}

snake_status_t snake_scp3_from_planar(const snake_scp_t *in, snake_scp3_t *out)
{
    snake_status_t st;
    if (out == NULL) return SNAKE_E_NULL;
    st = snake_scp_check(in);
    if (st != SNAKE_OK) return st;
    out->p = fw_v3(in->p.x, in->p.y, 0.0f);
    out->psi = in->psi;
    out->alpha = in->alpha;
    out->beta = 0.0f;
    return SNAKE_OK;
}

snake_status_t snake_scp3_place(const snake_scp3_t *prev, float dx, float dy, float dz, float psi,
                                float alpha, float beta, snake_scp3_t *out)
{
    snake_status_t st;
    snake_scp3_t next;
    float c, s;
    if (out == NULL) return SNAKE_E_NULL;
    st = snake_scp3_check(prev);
    if (st != SNAKE_OK) return st;
    if (!fw_finite(dx) || !fw_finite(dy) || !fw_finite(dz) || !fw_finite(psi) ||
        !fw_finite(alpha) || !fw_finite(beta)) {
        return SNAKE_E_NONFINITE;
    }
    if (!(fabsf(beta) < 0.5f * SNAKE_PI)) return SNAKE_E_RANGE;
    /* the same arithmetic as the planar snake_scp_place for x and y */
    c = cosf(prev->psi);
    s = sinf(prev->psi);
    next.p.x = prev->p.x + c * dx - s * dy;
    next.p.y = prev->p.y + s * dx + c * dy;
    next.p.z = prev->p.z + dz;
    next.psi = psi;
    next.alpha = alpha;
    next.beta = beta;
    if (!fw_finite3(next.p)) return SNAKE_E_NONFINITE;
    *out = next;
    return SNAKE_OK;
}

static snake_vec3_t tangent_of(const snake_scp3_t *scp)
{
    const float yaw = scp->psi + scp->alpha, cb = cosf(scp->beta);
    return fw_v3(cb * cosf(yaw), cb * sinf(yaw), sinf(scp->beta));
}

snake_status_t snake_scp3_tangent(const snake_scp3_t *scp, snake_vec3_t *t)
{
    snake_status_t st;
    if (t == NULL) return SNAKE_E_NULL;
    st = snake_scp3_check(scp);
    if (st != SNAKE_OK) return st;
    *t = tangent_of(scp);
    return SNAKE_OK;
}

snake_status_t snake_scp3_from_tangent(snake_vec3_t p, snake_vec3_t t, snake_scp3_t *out)
{
    float h, n;
    if (out == NULL) return SNAKE_E_NULL;
    if (!fw_finite3(p) || !fw_finite3(t)) return SNAKE_E_NONFINITE;
    n = fw_norm3(t);
    if (!(n > 0.0f) || !fw_finite(n)) return SNAKE_E_RANGE;
    h = sqrtf(t.x * t.x + t.y * t.y);
    if (!(h > 0.0f)) return SNAKE_E_RANGE; /* vertical: |beta| = pi/2 */
    out->p = p;
    out->psi = 0.0f;
    out->alpha = atan2f(t.y, t.x);
    out->beta = atan2f(t.z, h);
    return SNAKE_OK;
}

/* Power form of the cubic P0, P0 + ha ta, P3 - hb tb, P3. */
static void cubic_from_handles(snake_vec3_t p0, snake_vec3_t p3, snake_vec3_t ta, float ha,
                               snake_vec3_t tb, float hb, snake_seg3_t *g)
{
    const snake_vec3_t q1 = fw_add3(p0, fw_scale3(ta, ha));
    const snake_vec3_t q2 = fw_sub3(p3, fw_scale3(tb, hb));
    g->c0 = p0;
    g->c1 = fw_scale3(fw_sub3(q1, p0), 3.0f);
    g->c2 = fw_scale3(fw_add3(fw_sub3(p0, fw_scale3(q1, 2.0f)), q2), 3.0f);
    g->c3 = fw_add3(fw_sub3(p3, p0), fw_scale3(fw_sub3(q1, q2), 3.0f));
}

/* Both SCPs in one horizontal plane, both tangents horizontal: the planar
 * library builds the quadratic, stored with c3 = 0 (see fw_seg3_at). */
static snake_status_t planar_segment(const snake_scp3_t *a, const snake_scp3_t *b,
                                     snake_seg3_t *out)
{
    snake_scp_t pa, pb;
    snake_bezier_t bz;
    snake_vec2_t qa, qb;
    snake_status_t st;
    pa.p = fw_v2(a->p.x, a->p.y);
    pa.psi = a->psi;
    pa.alpha = a->alpha;
    pb.p = fw_v2(b->p.x, b->p.y);
    pb.psi = b->psi;
    pb.alpha = b->alpha;
    st = snake_bezier_from_scps(&pa, &pb, &bz);
    if (st != SNAKE_OK) return st;
    fw_bezier_poly(&bz, &qa, &qb);
    out->c0 = fw_v3(bz.p0.x, bz.p0.y, a->p.z);
    out->c1 = fw_v3(qb.x, qb.y, 0.0f);
    out->c2 = fw_v3(qa.x, qa.y, 0.0f);
    out->c3 = fw_v3(0.0f, 0.0f, 0.0f);
    return SNAKE_OK;
}

snake_status_t snake_seg3_from_scps(const snake_scp3_t *a, const snake_scp3_t *b, snake_seg3_t *out)
{
    snake_status_t st;
    snake_vec3_t ta, tb, d;
    float len, c, e, f, den, ha, hb;
    snake_seg3_t g;

    if (out == NULL) return SNAKE_E_NULL;
    st = snake_scp3_check(a);
    if (st != SNAKE_OK) return st;
    st = snake_scp3_check(b);
    if (st != SNAKE_OK) return st;
    if (a->p.z == b->p.z && a->beta == 0.0f && b->beta == 0.0f) {
        st = planar_segment(a, b, &g);
        if (st == SNAKE_OK) *out = g;
        return st;
    }
    ta = tangent_of(a);
    tb = tangent_of(b);
    d = fw_sub3(b->p, a->p);
    len = fw_norm3(d);
    if (!fw_finite(len)) return SNAKE_E_NONFINITE;
    /* Closest points a.p + sa ta and b.p + sb tb of the two tangent lines:
     * sa = (e - c f) / (1 - c^2), sb = (c e - f) / (1 - c^2). */
    c = fw_dot3(ta, tb);
    e = fw_dot3(d, ta);
    f = fw_dot3(d, tb);
    den = 1.0f - c * c;
    ha = hb = len / 3.0f;
    if (den > PARALLEL_EPS2) {
        const float sa = (e - c * f) / den, sb = (c * e - f) / den;
        if (sa > 0.0f && sb < 0.0f && sa < FAR_FACTOR * len && -sb < FAR_FACTOR * len) {
            ha = (2.0f / 3.0f) * sa;
            hb = -(2.0f / 3.0f) * sb;
        }
    }
    cubic_from_handles(a->p, b->p, ta, ha, tb, hb, &g);
    if (!fw_finite3(g.c1) || !fw_finite3(g.c2) || !fw_finite3(g.c3)) return SNAKE_E_NONFINITE;
    *out = g;
    return SNAKE_OK;
}

static snake_status_t check_s(const snake_seg3_t *g, float s, float *clamped)
{
    if (g == NULL) return SNAKE_E_NULL;
    if (!fw_finite(s)) return SNAKE_E_NONFINITE;
    return fw_param_clamp(s, clamped);
}

snake_status_t snake_seg3_eval(const snake_seg3_t *g, float s, snake_vec3_t *point)
{
    float sc;
    snake_status_t st = check_s(g, s, &sc);
    if (st != SNAKE_OK) return st;
    if (point == NULL) return SNAKE_E_NULL;
    *point = fw_seg3_at(g, sc);
    return SNAKE_OK;
}

snake_status_t snake_seg3_deriv(const snake_seg3_t *g, float s, snake_vec3_t *deriv)
{
    float sc;
    snake_status_t st = check_s(g, s, &sc);
    if (st != SNAKE_OK) return st;
    if (deriv == NULL) return SNAKE_E_NULL;
    *deriv = fw_seg3_d_at(g, sc);
    return SNAKE_OK;
}

float fw_seg3_arc(const snake_seg3_t *g, float s0, float s1)
{
    static const float node[5] = FW_GL5_NODES;
    static const float weight[5] = FW_GL5_WEIGHTS;
    const float half = 0.5f * (s1 - s0), mid = 0.5f * (s1 + s0);
    float sum = 0.0f;
    int k;
    for (k = 0; k < 5; ++k) sum += weight[k] * fw_norm3(fw_seg3_d_at(g, mid + half * node[k]));
    return sum * half;
}

snake_status_t snake_seg3_arc_length(const snake_seg3_t *g, float s0, float s1, float *length)
{
    float c0, c1;
    snake_status_t st = check_s(g, s0, &c0);
    if (st != SNAKE_OK) return st;
    st = check_s(g, s1, &c1);
    if (st != SNAKE_OK) return st;
    if (length == NULL) return SNAKE_E_NULL;
    if (c1 < c0) return SNAKE_E_RANGE;
    *length = fw_seg3_arc(g, c0, c1);
    return SNAKE_OK;
}
