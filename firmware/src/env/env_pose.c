/* SPDX-License-Identifier: MIT
 * env_pose.c - the body's planar pose from joint angles, IMU and contacts
 * (snake/env_pose.h; docs/pose.md).
 */
#include "snake/env_pose.h"

#include <math.h>
#include <stddef.h>

#define POSE_PI       3.14159265f
#define POSE_TWO_PI   6.28318531f
#define POSE_MAX_YAW  1.0e4f
#define POSE_MAX_RATE 1.0e3f
#define POSE_MAX_F    1.0e5f

static int finite_f(float v)
{
    return v - v == 0.0f;
}

snake_status_t snake_pose_config_default(snake_pose_config_t *c, uint16_t n_links,
                                         float half_length)
{
    if (c == NULL) return SNAKE_E_NULL;
    if (!finite_f(half_length)) return SNAKE_E_NONFINITE;
    if (n_links < 2u || n_links > SNAKE_MAX_LINKS || !(half_length > 0.0f) || half_length > 10.0f)
        return SNAKE_E_RANGE;
    c->n_links = n_links;
    c->half_length = half_length;
    c->mass = 1.0f;
    c->g = 9.81f;
    c->mu_t = 0.1f;
    c->mu_n = 1.0f;
    c->eps = 1.0e-3f;
    c->contact_gain = 1.0e5f;
    c->end_band = 0.1f * half_length;
    c->end_cos = 0.70710678f;
    c->end_sin = 0.70710678f;
    c->end_cap = 1.0f;
    c->max_iter = 3u;
    c->tol = 1.0e-4f;
    return SNAKE_OK;
}

static snake_status_t config_check(const snake_pose_config_t *c)
{
    const float f[12] = {c->half_length, c->mass,    c->g,       c->mu_t,
                         c->mu_n,        c->eps,     c->tol,     c->contact_gain,
                         c->end_band,    c->end_cos, c->end_sin, c->end_cap};
    unsigned i;
    for (i = 0; i < 12u; ++i) {
        if (!finite_f(f[i])) return SNAKE_E_NONFINITE;
    }
    if (c->n_links < 2u || c->n_links > SNAKE_MAX_LINKS) return SNAKE_E_RANGE;
    if (!(c->half_length > 0.0f) || c->half_length > 10.0f) return SNAKE_E_RANGE;
    if (!(c->mass >= 1.0e-3f) || c->mass > 1.0e3f || !(c->g > 0.0f) || c->g > 100.0f)
        return SNAKE_E_RANGE;
    if (!(c->mu_t >= 0.0f) || c->mu_t > 10.0f || !(c->mu_n >= 0.0f) || c->mu_n > 10.0f)
        return SNAKE_E_RANGE;
    if (!(c->eps >= 1.0e-6f) || c->eps > 1.0f || !(c->tol >= 1.0e-9f) || c->tol > 1.0f)
        return SNAKE_E_RANGE;
    if (!(c->end_band >= 0.0f) || c->end_band > c->half_length || fabsf(c->end_cos) > 1.0f ||
        fabsf(c->end_sin) > 1.0f || !(c->end_cap >= 0.0f) || c->end_cap > 100.0f)
        return SNAKE_E_RANGE;
    if (c->max_iter < 1u || c->max_iter > 50u || !(c->contact_gain >= 0.0f) ||
        c->contact_gain > 1.0e7f)
        return SNAKE_E_RANGE;
    return SNAKE_OK;
}

snake_status_t snake_pose_init(snake_pose_t *p, const snake_pose_config_t *c, float px, float py)
{
    snake_status_t st;
    uint16_t i;
    if (p == NULL || c == NULL) return SNAKE_E_NULL;
    if (!finite_f(px) || !finite_f(py)) return SNAKE_E_NONFINITE;
    st = config_check(c);
    if (st != SNAKE_OK) return st;
    p->cfg = *c;
    p->px = px;
    p->py = py;
    p->vx = p->vy = 0.0f;
    p->theta_bar = 0.0f;
    for (i = 0; i < SNAKE_MAX_LINKS; ++i) {
        p->theta[i] = 0.0f;
        p->x[i] = px;
        p->y[i] = py;
        p->work.c[i] = p->work.s[i] = 0.0f;
        p->work.rx[i] = p->work.ry[i] = p->work.wx[i] = p->work.wy[i] = 0.0f;
        p->work.om[i] = 0.0f;
    }
    p->updates = 0u;
    p->not_converged = 0u;
    return SNAKE_OK;
}

static snake_status_t input_check(const snake_pose_t *p, const snake_pose_input_t *in)
{
    const snake_pose_config_t *c = &p->cfg;
    uint16_t i;
    if (in->phi == NULL || in->dphi == NULL) return SNAKE_E_NULL;
    if (in->n_contacts > 0u && in->contacts == NULL) return SNAKE_E_NULL;
    if (!finite_f(in->yaw) || !finite_f(in->yaw_rate) || !finite_f(in->dt))
        return SNAKE_E_NONFINITE;
    if (in->n_joints + 1u != c->n_links) return SNAKE_E_RANGE;
    for (i = 0; i < in->n_joints; ++i) {
        if (!finite_f(in->phi[i]) || !finite_f(in->dphi[i])) return SNAKE_E_NONFINITE;
        if (fabsf(in->phi[i]) > POSE_TWO_PI || fabsf(in->dphi[i]) > POSE_MAX_RATE)
            return SNAKE_E_RANGE;
    }
    if (!(in->dt > 0.0f) || in->dt > 1.0f || fabsf(in->yaw) > POSE_MAX_YAW ||
        fabsf(in->yaw_rate) > POSE_MAX_RATE || in->n_contacts > SNAKE_POSE_MAX_CONTACTS)
        return SNAKE_E_RANGE;
    for (i = 0; i < in->n_contacts; ++i) {
        const snake_pose_contact_t *k = &in->contacts[i];
        if (!finite_f(k->s) || !finite_f(k->side) || !finite_f(k->force)) return SNAKE_E_NONFINITE;
        if (k->link < 1u || k->link > c->n_links || (k->side != 1.0f && k->side != -1.0f) ||
            fabsf(k->s) > c->half_length || !(k->force >= 0.0f) || k->force > POSE_MAX_F)
            return SNAKE_E_RANGE;
    }
    return SNAKE_OK;
}

snake_status_t snake_pose_check(const snake_pose_t *p, const snake_pose_input_t *in)
{
    if (p == NULL || in == NULL) return SNAKE_E_NULL;
    if (config_check(&p->cfg) != SNAKE_OK) return SNAKE_E_RANGE; /* corrupted behind the API */
    return input_check(p, in);
}

/* The head's angle of this update: the yaw in the branch nearest the last. */
static float head_angle(const snake_pose_t *p, float yaw)
{
    float d;
    if (p->updates == 0u) return yaw;
    d = yaw - p->theta[p->cfg.n_links - 1u];
    d -= POSE_TWO_PI * floorf((d + POSE_PI) / POSE_TWO_PI);
    return p->theta[p->cfg.n_links - 1u] + d;
}

/* cos and sin of x: x - k pi/2 (pi/2 in two parts) in [-pi/4, pi/4], then
 * the Taylor polynomials to x^8 and x^9 (error below 4e-8 there): about a
 * fifth of the instructions of newlib's cosf and sinf together. |x| <= 2e4
 * (the update's bounds), where the reduction loses at most 1e-3 rad. */
static void sin_cos(float x, float *c, float *s)
{
    const float u = x * 0.63661977f;
    const int32_t ki = (int32_t)(u >= 0.0f ? u + 0.5f : u - 0.5f); /* the nearest */
    const float k = (float)ki;
    const float r = (x - k * 1.5703125f) - k * 4.83826794e-4f;
    const float r2 = r * r;
    const float cr =
        1.0f + r2 * (-0.5f + r2 * (4.16666667e-2f + r2 * (-1.38888889e-3f + r2 * 2.48015873e-5f)));
    const float sr =
        r * (1.0f + r2 * (-1.66666667e-1f +
                          r2 * (8.33333333e-3f + r2 * (-1.98412698e-4f + r2 * 2.75573192e-6f))));
    const uint32_t q = (uint32_t)ki & 3u; /* k mod 4, two's complement */
    *c = q == 0u ? cr : (q == 1u ? -sr : (q == 2u ? -cr : sr));
    *s = q == 0u ? sr : (q == 1u ? cr : (q == 2u ? -sr : -cr));
}

/* Step 1: cos, sin, r_i (about the centre of mass) and dr_i into work,
 * from the head link (whose angle is th_head) to the tail. */
static void shape(snake_pose_t *p, const snake_pose_input_t *in, float th_head)
{
    const uint16_t n = p->cfg.n_links;
    const float l = p->cfg.half_length;
    float th = th_head, om = in->yaw_rate, cp = 0.0f, sp = 0.0f, omp = 0.0f;
    float ax = 0.0f, ay = 0.0f, bx = 0.0f, by = 0.0f, mx = 0.0f, my = 0.0f, mbx = 0.0f, mby = 0.0f;
    uint16_t i = n;
    while (i-- > 0u) {
        float ci, si;
        sin_cos(th, &ci, &si);
        if (i + 1u < n) { /* a_i, b_i: link i's centre and velocity relative to the head's */
            ax -= l * (ci + cp);
            ay -= l * (si + sp);
            bx += l * (si * om + sp * omp);
            by -= l * (ci * om + cp * omp);
        }
        p->work.c[i] = ci;
        p->work.s[i] = si;
        p->work.rx[i] = ax;
        p->work.ry[i] = ay;
        p->work.wx[i] = bx;
        p->work.wy[i] = by;
        p->work.om[i] = om;
        mx += ax;
        my += ay;
        mbx += bx;
        mby += by;
        cp = ci;
        sp = si;
        omp = om;
        if (i > 0u) {
            th += in->phi[i - 1u];
            om += in->dphi[i - 1u];
        }
    }
    mx /= (float)n;
    my /= (float)n;
    mbx /= (float)n;
    mby /= (float)n;
    for (i = 0; i < n; ++i) {
        p->work.rx[i] -= mx;
        p->work.ry[i] -= my;
        p->work.wx[i] -= mbx;
        p->work.wy[i] -= mby;
    }
}

/* 1 if contact k is on a link's end cap (within end_band of its end). */
static int is_end(const snake_pose_t *p, const snake_pose_contact_t *k)
{
    return fabsf(k->s) >= p->cfg.half_length - p->cfg.end_band;
}

/* The unit direction from contact k's link towards its obstacle: side n
 * on the link's side, end_cos side n + end_sin sgn(s) t on an end cap. */
static void toward(const snake_pose_t *p, const snake_pose_contact_t *k, float *dx, float *dy)
{
    const uint16_t j = (uint16_t)(k->link - 1u);
    const float ci = p->work.c[j], si = p->work.s[j];
    float a = k->side, b = 0.0f;
    if (is_end(p, k)) {
        a = p->cfg.end_cos * k->side;
        b = p->cfg.end_sin * (k->s > 0.0f ? 1.0f : -1.0f);
    }
    *dx = -a * si + b * ci; /* a n + b t, n = (-s, c), t = (c, s) */
    *dy = a * ci + b * si;
}

/* The sensed forces of the contacts on end caps, and with contact_gain = 0
 * of all: each pushes its link away from its obstacle; an end cap's at most
 * end_cap times the ground's whole friction N m g max(mu_t, mu_n). */
static void contact_force(const snake_pose_t *p, const snake_pose_input_t *in, float *fx, float *fy)
{
    const snake_pose_config_t *c = &p->cfg;
    const float cap =
        c->end_cap * (float)c->n_links * c->mass * c->g * (c->mu_n > c->mu_t ? c->mu_n : c->mu_t);
    uint16_t i;
    *fx = *fy = 0.0f;
    for (i = 0; i < in->n_contacts; ++i) {
        float dx, dy, f;
        if (p->cfg.contact_gain > 0.0f && !is_end(p, &in->contacts[i])) continue;
        toward(p, &in->contacts[i], &dx, &dy);
        f = in->contacts[i].force;
        if (cap > 0.0f && f > cap && is_end(p, &in->contacts[i])) f = cap;
        *fx -= f * dx;
        *fy -= f * dy;
    }
}

/* With contact_gain > 0, the penalty at V of the contacts on a link's side
 * (end caps: contact_force): a contact point that would move towards its
 * obstacle, u = d . v_c > 0 (d from toward, v_c = v_i + s omega_i n_i),
 * adds gain u^2 / 2, and its gradient and Hessian to g, h. */
static float contacts(const snake_pose_t *p, const snake_pose_input_t *in, float vx, float vy,
                      float *g, float *h)
{
    const float w = p->cfg.contact_gain;
    float e = 0.0f;
    uint16_t i;
    for (i = 0; w > 0.0f && i < in->n_contacts; ++i) {
        const snake_pose_contact_t *k = &in->contacts[i];
        const uint16_t j = (uint16_t)(k->link - 1u);
        float nx, ny, u;
        toward(p, k, &nx, &ny);
        u = nx * (vx + p->work.wx[j] - k->s * p->work.om[j] * p->work.s[j]) +
            ny * (vy + p->work.wy[j] + k->s * p->work.om[j] * p->work.c[j]);
        if (u <= 0.0f || is_end(p, k)) continue;
        e += 0.5f * w * u * u;
        g[0] += w * u * nx;
        g[1] += w * u * ny;
        h[0] += w * nx * nx;
        h[1] += w * nx * ny;
        h[2] += w * ny * ny;
    }
    return e;
}

/* The step's objective at V = (vx, vy) without its inertia and contact
 * terms: sum_i m g (mu_t Phi(v_t) + mu_n Phi(v_n)), Phi(v) = sqrt(v^2 +
 * eps^2); also its gradient g[2] and Hessian h[3] (xx, xy, yy). */
static float friction(const snake_pose_t *p, const snake_pose_input_t *in, float vx, float vy,
                      float *g, float *h)
{
    const snake_pose_config_t *c = &p->cfg;
    const float e2 = c->eps * c->eps, w = c->mass * c->g;
    float e = 0.0f, gx = 0.0f, gy = 0.0f, hxx = 0.0f, hxy = 0.0f, hyy = 0.0f;
    uint16_t i;
    for (i = 0; i < c->n_links; ++i) {
        const float ci = p->work.c[i], si = p->work.s[i];
        const float ux = vx + p->work.wx[i], uy = vy + p->work.wy[i];
        const float vt = ci * ux + si * uy, vn = ci * uy - si * ux;
        const float pt = sqrtf(vt * vt + e2), pn = sqrtf(vn * vn + e2);
        const float it = 1.0f / pt, jn = 1.0f / pn;
        const float dt = c->mu_t * vt * it, dn = c->mu_n * vn * jn;
        const float kt = c->mu_t * e2 * it * it * it, kn = c->mu_n * e2 * jn * jn * jn;
        e += c->mu_t * pt + c->mu_n * pn;
        gx += dt * ci - dn * si;
        gy += dt * si + dn * ci;
        hxx += kt * ci * ci + kn * si * si;
        hxy += (kt - kn) * ci * si;
        hyy += kt * si * si + kn * ci * ci;
    }
    e *= w;
    g[0] = w * gx;
    g[1] = w * gy;
    h[0] = w * hxx;
    h[1] = w * hxy;
    h[2] = w * hyy;
    return e + contacts(p, in, vx, vy, g, h);
}

typedef struct {
    const snake_pose_input_t *in;
    float k, v0x, v0y, fx, fy; /* inertia N m / dt, the previous V, the contact force */
} step_t;

static float objective(const step_t *q, float f, float vx, float vy)
{
    const float dx = vx - q->v0x, dy = vy - q->v0y;
    return 0.5f * q->k * (dx * dx + dy * dy) - q->fx * vx - q->fy * vy + f;
}

/* Step 2: the implicit Euler step's V by damped Newton: a step is halved
 * until it lowers the objective; at most max_iter evaluations of it in all
 * (the first at the previous V). Returns 1 if a step fell below tol. */
static int solve(const snake_pose_t *p, const step_t *q, float *vx, float *vy)
{
    const float tol2 = p->cfg.tol * p->cfg.tol;
    float g[2], h[3], x = q->v0x, y = q->v0y;
    float e = objective(q, friction(p, q->in, x, y, g, h), x, y);
    uint16_t evals = 1u;
    int done = 0;
    while (!done) {
        const float gx = g[0] + q->k * (x - q->v0x) - q->fx;
        const float gy = g[1] + q->k * (y - q->v0y) - q->fy;
        const float a = h[0] + q->k, b = h[1], d = h[2] + q->k;
        const float det = a * d - b * b; /* > 0: H >= k I */
        float sx = -(d * gx - b * gy) / det, sy = -(a * gy - b * gx) / det, en = e;
        done = 1;
        while (sx * sx + sy * sy >= tol2) {
            if (evals >= p->cfg.max_iter) {
                *vx = x;
                *vy = y;
                return 0;
            }
            en = objective(q, friction(p, q->in, x + sx, y + sy, g, h), x + sx, y + sy);
            evals++;
            if (en <= e) {
                done = 0;
                break;
            }
            sx *= 0.5f;
            sy *= 0.5f;
        }
        if (!done) {
            x += sx;
            y += sy;
            e = en;
        }
    }
    *vx = x;
    *vy = y;
    return 1;
}

snake_status_t snake_pose_update(snake_pose_t *p, const snake_pose_input_t *in)
{
    const snake_pose_config_t *c;
    float th, vx, vy, px, py, tb = 0.0f;
    step_t q;
    snake_status_t st;
    int conv;
    uint16_t i, n;
    if (p == NULL || in == NULL) return SNAKE_E_NULL;
    if (p->cfg.n_links < 2u || p->cfg.n_links > SNAKE_MAX_LINKS)
        return SNAKE_E_RANGE; /* corrupted */
    st = input_check(p, in);
    if (st != SNAKE_OK) return st;
    c = &p->cfg;
    n = c->n_links;
    th = head_angle(p, in->yaw);
    shape(p, in, th);
    q.in = in;
    q.k = (float)n * c->mass / in->dt;
    q.v0x = p->vx;
    q.v0y = p->vy;
    contact_force(p, in, &q.fx, &q.fy);
    conv = solve(p, &q, &vx, &vy);
    px = p->px + 0.5f * in->dt * (p->vx + vx);
    py = p->py + 0.5f * in->dt * (p->vy + vy);
    if (!finite_f(vx) || !finite_f(vy) || !finite_f(px) || !finite_f(py) ||
        !finite_f(px + p->work.rx[0]) || !finite_f(py + p->work.ry[0]))
        return SNAKE_E_NONFINITE;
    p->vx = vx;
    p->vy = vy;
    p->px = px;
    p->py = py;
    for (i = n; i-- > 0u;) { /* step 3 */
        p->theta[i] = th;
        tb += th;
        p->x[i] = px + p->work.rx[i];
        p->y[i] = py + p->work.ry[i];
        if (i > 0u) th += in->phi[i - 1u];
    }
    p->theta_bar = tb / (float)n;
    p->updates++;
    if (!conv) p->not_converged++;
    return SNAKE_OK;
}
