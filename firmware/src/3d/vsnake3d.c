/* SPDX-License-Identifier: MIT
 * vsnake3d.c - aligning the 3-D virtual snake and its universal-joint angles.
 *
 * The chord search: on a cubic segment f(t) = |B(t) - c|^2 - r^2 has degree
 * six, too high for the planar code's closed-form cuts. Instead each segment
 * is cut into pieces; a piece whose four Bezier control points lie strictly
 * inside the sphere lies inside it whole (convex hull in a convex ball) and
 * is skipped without sampling; on the others f is sampled and the first
 * sign change from inside to outside is solved by Newton kept inside its
 * bracket. The search starts inside the sphere (at its centre), so the first
 * sign change is the nearest crossing at the sampling resolution.
 */
#include "snake/vsnake3d.h"
#include "fw_internal3d.h"

#define PIECES  16
#define SAMPLES 8

typedef struct {
    const snake_seg3_t *g;
    snake_vec3_t centre;
    float r2;
} chord3_t;

static float f_at(const chord3_t *f, float t, float *df)
{
    const snake_vec3_t p = fw_sub3(fw_seg3_at(f->g, t), f->centre);
    if (df != NULL) *df = 2.0f * fw_dot3(p, fw_seg3_d_at(f->g, t));
    return fw_dot3(p, p) - f->r2;
}

static int hull_inside(const chord3_t *f, float u, float v)
{
    const float h = (v - u) / 3.0f;
    const snake_vec3_t p0 = fw_sub3(fw_seg3_at(f->g, u), f->centre);
    const snake_vec3_t p3 = fw_sub3(fw_seg3_at(f->g, v), f->centre);
    const snake_vec3_t q1 = fw_add3(p0, fw_scale3(fw_seg3_d_at(f->g, u), h));
    const snake_vec3_t q2 = fw_sub3(p3, fw_scale3(fw_seg3_d_at(f->g, v), h));
    return fw_dot3(p0, p0) < f->r2 && fw_dot3(p3, p3) < f->r2 && fw_dot3(q1, q1) < f->r2 &&
           fw_dot3(q2, q2) < f->r2;
}

/* Root between xin (f < 0) and xout (f >= 0), either order. */
static float solve(const chord3_t *f, float xin, float xout, float gin, float gout)
{
    float x = xin + (xout - xin) * (-gin / (gout - gin));
    int it;
    if (gout == 0.0f) return xout;
    for (it = 0; it < 40; ++it) {
        float g, dg, xn;
        const float lo = xin < xout ? xin : xout, hi = xin < xout ? xout : xin;
        if (!(x > lo && x < hi)) x = 0.5f * (xin + xout);
        g = f_at(f, x, &dg);
        if (fabsf(g) <= 1e-7f * f->r2) return x;
        if (g < 0.0f)
            xin = x;
        else
            xout = x;
        xn = dg != 0.0f ? x - g / dg : 0.5f * (xin + xout);
        if (!(xn > (xin < xout ? xin : xout) && xn < (xin < xout ? xout : xin)))
            xn = 0.5f * (xin + xout);
        if (fabsf(xn - x) <= 1e-7f) return xn;
        x = xn;
    }
    return x;
}

/* The first crossing in [near, far] (scan from near, which is inside). */
static int segment_scan(const chord3_t *f, float near, float far, float *t)
{
    const float step = (far - near) / (float)PIECES;
    float x_prev = near, g_prev;
    int k, m;
    if (near == far) return 0;
    g_prev = f_at(f, near, NULL);
    for (k = 0; k < PIECES; ++k) {
        const float a = near + (float)k * step, b = (k == PIECES - 1) ? far : a + step;
        if (hull_inside(f, a < b ? a : b, a < b ? b : a)) {
            x_prev = b;
            g_prev = -1.0f; /* inside (only its sign is used, and by solve's guess) */
            continue;
        }
        if (x_prev != a) g_prev = f_at(f, a, NULL);
        x_prev = a;
        for (m = 1; m <= SAMPLES; ++m) {
            const float x = (m == SAMPLES) ? b : a + (b - a) * ((float)m / (float)SAMPLES);
            const float g = f_at(f, x, NULL);
            if (g >= 0.0f && g_prev < 0.0f) {
                *t = solve(f, x_prev, x, g_prev, g);
                return 1;
            }
            x_prev = x;
            g_prev = g;
        }
    }
    return 0;
}

static int chord_raw(const snake_curve3_t *c, snake_vec3_t centre, float radius, float s_from,
                     int dir, float *s_out, snake_vec3_t *p_out)
{
    const int nseg = (int)c->count - 1;
    const int step = dir < 0 ? -1 : 1;
    int i = (int)floorf(s_from);
    float near;
    chord3_t f;
    if (i > nseg - 1) i = nseg - 1;
    near = s_from - (float)i;
    f.centre = centre;
    f.r2 = radius * radius;
    for (; i >= 0 && i < nseg; i += step) {
        float t;
        f.g = &c->seg[(c->first + i) % SNAKE_CURVE_CAPACITY];
        if (segment_scan(&f, near, dir < 0 ? 0.0f : 1.0f, &t)) {
            *s_out = (float)i + t;
            if (p_out != NULL) *p_out = fw_seg3_at(f.g, t);
            return 1;
        }
        near = dir < 0 ? 1.0f : 0.0f;
    }
    return 0;
}

static snake_status_t check_curve(const snake_curve3_t *c)
{
    if (c == NULL) return SNAKE_E_NULL;
    if (fw_ring_check(c->first, c->count) != SNAKE_OK) return SNAKE_E_RANGE;
    if (c->count < 2u) return SNAKE_E_EMPTY;
    return SNAKE_OK;
}

snake_status_t snake_vsnake3_chord_search(const snake_curve3_t *c, snake_vec3_t centre,
                                          float radius, float s_from, int dir, float *s_out)
{
    snake_status_t st;
    snake_vec3_t p;
    if (c == NULL || s_out == NULL) return SNAKE_E_NULL;
    if (!fw_finite3(centre) || !fw_finite(radius) || !fw_finite(s_from)) return SNAKE_E_NONFINITE;
    st = check_curve(c);
    if (st != SNAKE_OK) return st;
    if (radius <= 0.0f || dir == 0) return SNAKE_E_RANGE;
    if (s_from < 0.0f || s_from > snake_curve3_s_max(c)) return SNAKE_E_RANGE;
    /* the search needs S(s_from) inside the sphere */
    (void)snake_curve3_eval(c, s_from, &p);
    if (!(fw_dot3(fw_sub3(p, centre), fw_sub3(p, centre)) < radius * radius)) return SNAKE_E_RANGE;
    return chord_raw(c, centre, radius, s_from, dir, s_out, NULL) ? SNAKE_OK : SNAKE_E_NOT_FOUND;
}

/* The farther crossing of the ray origin + k u (k >= 0) with the sphere. */
static snake_vec3_t ray_point(snake_vec3_t origin, snake_vec3_t u, snake_vec3_t centre, float r)
{
    const snake_vec3_t w = fw_sub3(origin, centre);
    const float wu = fw_dot3(w, u);
    float disc = wu * wu - fw_dot3(w, w) + r * r, k;
    if (disc < 0.0f) disc = 0.0f;
    k = -wu + sqrtf(disc);
    if (k < 0.0f) k = 0.0f;
    return fw_add3(origin, fw_scale3(u, k));
}

/* Points from `from` towards `to` (dir -1 tail-wards, +1 head-wards): on the
 * curve while it lasts, then on the straight extension of its end tangent. */
static void walk(const snake_curve3_t *c, snake_vsnake3_t *v, int from, int to, int dir)
{
    const float L = v->link_length;
    int k = from;
    snake_scp3_t end_scp;
    snake_vec3_t end_dir;
    while (k != to) {
        const int next = k + dir;
        float s;
        if (!(v->inside[k] && chord_raw(c, v->point[k], L, v->s[k], dir, &s, &v->point[next])))
            break;
        v->s[next] = s;
        v->inside[next] = 1u;
        k = next;
    }
    if (k == to) return;
    if (dir < 0)
        (void)snake_curve3_scp(c, 0u, &end_scp);
    else
        (void)snake_curve3_last(c, &end_scp);
    (void)snake_scp3_tangent(&end_scp, &end_dir);
    if (dir < 0) end_dir = fw_scale3(end_dir, -1.0f);
    v->point[k + dir] = ray_point(end_scp.p, end_dir, v->point[k], L);
    v->inside[k + dir] = 0u;
    v->s[k + dir] = dir < 0 ? 0.0f : snake_curve3_s_max(c);
    for (k += dir; k != to; k += dir) {
        v->point[k + dir] = fw_add3(v->point[k], fw_scale3(end_dir, L));
        v->inside[k + dir] = 0u;
        v->s[k + dir] = v->s[k];
    }
}

static snake_vec3_t unit(snake_vec3_t a)
{
    const float n = fw_norm3(a);
    return n > 0.0f ? fw_scale3(a, 1.0f / n) : fw_v3(1.0f, 0.0f, 0.0f);
}

/* R a for a frame R = [ex ey ez]. */
static snake_vec3_t rot(const snake_frame3_t *r, float a, float b, float c)
{
    return fw_add3(fw_add3(fw_scale3(r->ex, a), fw_scale3(r->ey, b)), fw_scale3(r->ez, c));
}

static void joint_from_dir(const snake_frame3_t *a, snake_vec3_t d, float *yaw, float *pitch)
{
    const float wx = fw_dot3(a->ex, d), wy = fw_dot3(a->ey, d), wz = fw_dot3(a->ez, d);
    *yaw = atan2f(-wy, wx);
    *pitch = atan2f(-wz, sqrtf(wx * wx + wy * wy));
}

static void joint_apply(const snake_frame3_t *a, float yaw, float pitch, snake_frame3_t *o)
{
    const float cy = cosf(yaw), sy = sinf(yaw), cp = cosf(pitch), sp = sinf(pitch);
    snake_frame3_t r;
    r.ex = rot(a, cy * cp, -sy * cp, -sp);
    r.ey = rot(a, sy, cy, 0.0f);
    r.ez = rot(a, cy * sp, -sy * sp, cp);
    *o = r;
}

/* Link i's frame and joint i from link i+1's frame b and link i's direction. */
static void joint_back(const snake_frame3_t *b, snake_vec3_t d, float *yaw, float *pitch,
                       snake_frame3_t *o)
{
    const float wx = fw_dot3(b->ex, d), wy = fw_dot3(b->ey, d), wz = fw_dot3(b->ez, d);
    const float sg = wx < 0.0f ? -1.0f : 1.0f;
    float cy, sy, cp, sp;
    snake_frame3_t r;
    *pitch = atan2f(sg * wz, sg * wx);
    *yaw = atan2f(wy, sg * sqrtf(wx * wx + wz * wz));
    cy = cosf(*yaw);
    sy = sinf(*yaw);
    cp = cosf(*pitch);
    sp = sinf(*pitch);
    r.ex = rot(b, cp * cy, sy, sp * cy);
    r.ey = rot(b, -cp * sy, cy, -sp * sy);
    r.ez = rot(b, -sp, 0.0f, cp);
    *o = r;
}

snake_status_t snake_joint3_from_dir(const snake_frame3_t *a, snake_vec3_t dir, float *yaw,
                                     float *pitch)
{
    if (a == NULL || yaw == NULL || pitch == NULL) return SNAKE_E_NULL;
    if (!fw_finite3(dir) || !fw_finite3(a->ex) || !fw_finite3(a->ey) || !fw_finite3(a->ez)) {
        return SNAKE_E_NONFINITE;
    }
    {
        /* dir in the frame, and its squared length there: beyond float (or
         * inf - inf) the angles would be NaN or wrong */
        const float wx = fw_dot3(a->ex, dir), wy = fw_dot3(a->ey, dir), wz = fw_dot3(a->ez, dir);
        if (!fw_finite(wx * wx + wy * wy + wz * wz)) return SNAKE_E_NONFINITE;
    }
    joint_from_dir(a, dir, yaw, pitch);
    return SNAKE_OK;
}

snake_status_t snake_joint3_apply(const snake_frame3_t *a, float yaw, float pitch,
                                  snake_frame3_t *out)
{
    snake_frame3_t r;
    if (a == NULL || out == NULL) return SNAKE_E_NULL;
    if (!fw_finite(yaw) || !fw_finite(pitch) || !fw_finite3(a->ex) || !fw_finite3(a->ey) ||
        !fw_finite3(a->ez)) {
        return SNAKE_E_NONFINITE;
    }
    joint_apply(a, yaw, pitch, &r);
    if (!fw_finite3(r.ex) || !fw_finite3(r.ey) || !fw_finite3(r.ez)) return SNAKE_E_NONFINITE;
    *out = r;
    return SNAKE_OK;
}

/* Straighten the links beyond joints off the curve (as the planar angles()). */
static void straighten(snake_vsnake3_t *v, int anchor)
{
    const int n = (int)v->n_links;
    const float L = v->link_length;
    int i;
    for (i = 1; i <= n; ++i) v->frame[i - 1].ex = unit(fw_sub3(v->point[i], v->point[i - 1]));
    for (i = anchor - 1; i >= 1; --i) {
        if (!v->inside[i]) {
            v->frame[i - 1].ex = v->frame[i].ex;
            v->point[i - 1] = fw_sub3(v->point[i], fw_scale3(v->frame[i - 1].ex, L));
        }
    }
    for (i = anchor + 1; i <= n - 1; ++i) {
        if (!v->inside[i]) {
            v->frame[i].ex = v->frame[i - 1].ex;
            v->point[i + 1] = fw_add3(v->point[i], fw_scale3(v->frame[i].ex, L));
        }
    }
}

/* Frames and joint angles, carried from the anchor link both ways. */
static void angles3(snake_vsnake3_t *v, int anchor)
{
    const int n = (int)v->n_links;
    const int a = anchor >= 1 ? anchor : 1;
    snake_frame3_t *fa = &v->frame[a - 1];
    snake_vec3_t z;
    int i;
    straighten(v, anchor);
    /* anchor frame: ex along the link, ez the vertical's part across it */
    z = fw_sub3(fw_v3(0.0f, 0.0f, 1.0f), fw_scale3(fa->ex, fa->ex.z));
    if (!(fw_norm3(z) > 1e-6f)) z = fw_cross3(fa->ex, fw_v3(0.0f, 1.0f, 0.0f));
    fa->ez = unit(z);
    fa->ey = fw_cross3(fa->ez, fa->ex);
    for (i = a; i <= n - 1; ++i) {
        float y = 0.0f, p = 0.0f;
        if (v->inside[i]) joint_from_dir(&v->frame[i - 1], v->frame[i].ex, &y, &p);
        joint_apply(&v->frame[i - 1], y, p, &v->frame[i]);
        v->yaw[i - 1] = y;
        v->pitch[i - 1] = p;
    }
    for (i = a - 1; i >= 1; --i) {
        float y, p;
        joint_back(&v->frame[i], v->inside[i] ? v->frame[i - 1].ex : v->frame[i].ex, &y, &p,
                   &v->frame[i - 1]);
        v->yaw[i - 1] = v->inside[i] ? y : 0.0f;
        v->pitch[i - 1] = v->inside[i] ? p : 0.0f;
    }
}

static snake_status_t finish(snake_vsnake3_t *v)
{
    int i;
    for (i = 0; i <= (int)v->n_links; ++i) {
        if (!fw_finite3(v->point[i])) break;
    }
    if (i > (int)v->n_links) {
        for (i = 0; i + 1 < (int)v->n_links; ++i) {
            if (!fw_finite(v->yaw[i]) || !fw_finite(v->pitch[i])) break;
        }
        if (i + 1 >= (int)v->n_links) return SNAKE_OK;
    }
    v->n_links = 0u;
    return SNAKE_E_NONFINITE;
}

static snake_status_t check_args(const snake_curve3_t *c, uint16_t n_links, float link_length,
                                 float s, const snake_vsnake3_t *out)
{
    snake_status_t st;
    if (c == NULL || out == NULL) return SNAKE_E_NULL;
    if (!fw_finite(link_length) || !fw_finite(s)) return SNAKE_E_NONFINITE;
    st = check_curve(c);
    if (st == SNAKE_E_EMPTY && (n_links < 2u || n_links > SNAKE_MAX_LINKS)) return SNAKE_E_RANGE;
    if (st != SNAKE_OK) return st;
    if (n_links < 2u || n_links > SNAKE_MAX_LINKS || !(link_length > 0.0f)) return SNAKE_E_RANGE;
    if (s < 0.0f || s > snake_curve3_s_max(c)) return SNAKE_E_RANGE;
    return SNAKE_OK;
}

snake_status_t snake_vsnake3_align_head(const snake_curve3_t *c, uint16_t n_links,
                                        float link_length, float s_head, snake_vsnake3_t *out)
{
    snake_status_t st = check_args(c, n_links, link_length, s_head, out);
    if (st != SNAKE_OK) return st;
    out->n_links = n_links;
    out->link_length = link_length;
    out->s[n_links] = s_head;
    out->inside[n_links] = 1u;
    (void)snake_curve3_eval(c, s_head, &out->point[n_links]);
    walk(c, out, (int)n_links, 0, -1);
    angles3(out, (int)n_links);
    return finish(out);
}

snake_status_t snake_vsnake3_align_joint(const snake_curve3_t *c, uint16_t n_links,
                                         float link_length, uint16_t joint, float s_joint,
                                         snake_vsnake3_t *out)
{
    snake_status_t st = check_args(c, n_links, link_length, s_joint, out);
    if (st != SNAKE_OK) return st;
    if (joint > n_links) return SNAKE_E_RANGE;
    out->n_links = n_links;
    out->link_length = link_length;
    out->s[joint] = s_joint;
    out->inside[joint] = 1u;
    (void)snake_curve3_eval(c, s_joint, &out->point[joint]);
    walk(c, out, (int)joint, 0, -1);
    walk(c, out, (int)joint, (int)n_links, 1);
    angles3(out, (int)joint);
    return finish(out);
}
