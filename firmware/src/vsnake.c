/* SPDX-License-Identifier: MIT
 * vsnake.c - aligning the virtual snake on the shape curve (IV-E).
 *
 * The one hard part is the chord search: on a segment B(t) = p0 + b t + a t^2
 * the squared distance to a point c, f(t) = |B(t) - c|^2 - r^2, is a quartic
 * in t with up to four roots in [0, 1]. Sampling can step over a pair of
 * close roots, and Newton from a guess can jump to a far one. Instead the
 * interval is cut where f is monotone: the roots of f'' (a quadratic, closed
 * form) cut it into pieces where f' is monotone, each holding at most one root
 * of f' (found by bracketing); those roots cut it into pieces where f is
 * monotone, each holding at most one root of f. Scanning the pieces in the
 * search direction and solving the first bracketed one (Newton inside the
 * bracket) gives exactly the nearest root, never a far one.
 */
#include "snake/vsnake.h"
#include "fw_internal.h"
#include "vsnake_internal.h"

typedef struct {
    snake_vec2_t a, b, q; /* B(t) - c = q + b t + a t^2 */
    float r2;
} chord_fn_t;

/* The function whose root bracket_root() finds, and its derivative, in one
 * pass over B(t) and B'(t): which = 0 is f (derivative f'), which = 1 is
 * f'/2 (derivative f''/2 = |B'|^2 + (B - c) . 2a). */
static inline float chord_eval(const chord_fn_t *f, int which, float t, float *deriv)
{
    const float x = f->q.x + t * (f->b.x + t * f->a.x);
    const float y = f->q.y + t * (f->b.y + t * f->a.y);
    const float dx = f->b.x + 2.0f * t * f->a.x, dy = f->b.y + 2.0f * t * f->a.y;
    if (which == 0) {
        *deriv = 2.0f * (x * dx + y * dy);
        return x * x + y * y - f->r2;
    }
    *deriv = dx * dx + dy * dy + 2.0f * (x * f->a.x + y * f->a.y);
    return x * dx + y * dy;
}

/* Root in [x0, x1] where the ends g0, g1 differ in sign (or one is 0):
 * Newton's method kept inside the bracket (a step that would leave it, or a
 * flat derivative, bisects instead). Newton converges quadratically near a
 * simple root, so a handful of iterations reaches `tol` (5 on average here);
 * the bracket makes it impossible to wander off to another root. */
static float bracket_root(const chord_fn_t *f, int which, float x0, float x1, float g0, float g1,
                          float tol, float start)
{
    float x;
    int it;
    if (g0 == 0.0f) return x0;
    if (g1 == 0.0f) return x1;
    /* the caller's guess if it lies in the bracket, else regula falsi */
    x = (start > x0 && start < x1) ? start : (x0 * g1 - x1 * g0) / (g1 - g0);
    for (it = 0; it < 40; ++it) {
        float gx, d, xn;
        if (!(x > x0 && x < x1)) x = 0.5f * (x0 + x1);
        gx = chord_eval(f, which, x, &d);
        /* For f itself, |f| <= 1e-7 r^2 puts the point within 5e-8 r of the
         * circle: done, without the extra step a step-size test costs. */
        if (gx == 0.0f || (which == 0 && fabsf(gx) <= 1e-7f * f->r2)) return x;
        if ((gx < 0.0f) == (g0 < 0.0f)) {
            x0 = x;
            g0 = gx;
        } else {
            x1 = x;
        }
        xn = (d != 0.0f) ? x - gx / d : 0.5f * (x0 + x1);
        if (!(xn > x0 && xn < x1)) xn = 0.5f * (x0 + x1);
        if (fabsf(xn - x) <= tol || x1 - x0 <= tol) return xn;
        x = xn;
    }
    return x;
}

/* Insert x into the sorted list pts[0..*n) if it lies strictly inside (lo, hi). */
static void add_cut(float *pts, int *n, float x, float lo, float hi)
{
    int k;
    if (!(x > lo && x < hi)) return;
    k = *n;
    while (k > 0 && pts[k - 1] > x) {
        pts[k] = pts[k - 1];
        --k;
    }
    pts[k] = x;
    ++*n;
}

/* A first guess for the crossing: from the piece's near end, where the
 * curve is at distance d < r from c, go (r - d) further along the curve at
 * its local speed. Exact for a straight segment through c, and within a
 * Newton step or two otherwise; bracket_root() ignores it if it falls
 * outside the bracket. */
static float first_guess(const chord_fn_t *f, float near, float g_near, int dir)
{
    const float d2 = g_near + f->r2;
    const float d = d2 > 0.0f ? sqrtf(d2) : 0.0f; /* (fmaxf is a libm call) */
    const float dx = f->b.x + 2.0f * near * f->a.x, dy = f->b.y + 2.0f * near * f->a.y;
    const float speed = sqrtf(dx * dx + dy * dy);
    if (!(speed > 0.0f)) return -1.0f;
    return near + (dir < 0 ? -1.0f : 1.0f) * (sqrtf(f->r2) - d) / speed;
}

/* The root of f between a piece's near end and `other` (a bracket), from the
 * near end's first guess; the bracket is ordered for the scan direction. */
static float solve_between(const chord_fn_t *f, float near, float g_near, float other,
                           float g_other, int dir)
{
    const float start = first_guess(f, near, g_near, dir);
    return dir < 0 ? bracket_root(f, 0, other, near, g_other, g_near, 1e-7f, start)
                   : bracket_root(f, 0, near, other, g_near, g_other, 1e-7f, start);
}

/* Does a monotone piece hold a root? g_far at the end away from the start of
 * the scan, g_near at the end it was entered from (already checked). */
static int has_root(float g_far, float g_near)
{
    return (g_far <= 0.0f && g_near > 0.0f) || (g_far >= 0.0f && g_near < 0.0f);
}

/*
 * Nearest root of f in [lo, hi] in direction dir: dir < 0 scans down from
 * hi and returns the largest root, dir > 0 scans up from lo and returns the
 * smallest. `skip_start` excludes a root exactly at the starting end (the
 * point the search starts from); skip_start = 2 also says that end is the
 * centre itself (walk()'s searches). Returns 1 and *t if found.
 *
 * The pieces are visited lazily in scan order, so the roots of f' beyond
 * the answer are never computed.
 */
static FW_COLD int segment_search(const chord_fn_t *f, float lo, float hi, int dir, int skip_start,
                                  float *t)
{
    float cuts[4];
    int n = 0, k;
    float near, g_near, d_unused;

    if (!(hi > lo)) return 0;

    /* Roots of f''/2 = 6|a|^2 t^2 + 6 a.b t + |b|^2 + 2 a.q cut [lo, hi]
     * into pieces on which f' is monotone. */
    {
        const float A = 6.0f * fw_dot(f->a, f->a);
        const float B = 6.0f * fw_dot(f->a, f->b);
        const float C = fw_dot(f->b, f->b) + 2.0f * fw_dot(f->a, f->q);
        cuts[n++] = lo;
        if (A > 0.0f) {
            const float disc = B * B - 4.0f * A * C;
            if (disc >= 0.0f) {
                const float sq = sqrtf(disc);
                const float qq = -0.5f * (B + (B >= 0.0f ? sq : -sq));
                if (qq != 0.0f) {
                    add_cut(cuts, &n, qq / A, lo, hi);
                    add_cut(cuts, &n, C / qq, lo, hi);
                } else {
                    add_cut(cuts, &n, 0.0f, lo, hi);
                }
            }
        }
        cuts[n++] = hi;
    }

    near = dir < 0 ? hi : lo;
    g_near = chord_eval(f, 0, near, &d_unused);
    if (g_near == 0.0f && skip_start == 0) {
        *t = near;
        return 1;
    }
    for (k = 0; k + 1 < n; ++k) {
        /* the k-th piece in scan order: entered at `enter`, left at `far` */
        const float enter = dir < 0 ? cuts[n - 1 - k] : cuts[k];
        const float far = dir < 0 ? cuts[n - 2 - k] : cuts[k + 1];
        float g_far;
        /* Searching from c = B(t_from) itself, f has its global minimum -r^2
         * at the start, so f' = 0 there and the first piece (where f' is
         * monotone) holds no other critical point: skip the noisy sign. */
        const float ge = (k == 0 && skip_start == 2) ? 0.0f : chord_eval(f, 1, enter, &d_unused);
        const float gf = chord_eval(f, 1, far, &d_unused);
        /* f' monotone here: at most one critical point of f inside */
        if ((ge < 0.0f && gf > 0.0f) || (ge > 0.0f && gf < 0.0f)) {
            const float crit = dir < 0 ? bracket_root(f, 1, far, enter, gf, ge, 1e-5f, -1.0f)
                                       : bracket_root(f, 1, enter, far, ge, gf, 1e-5f, -1.0f);
            const float g_crit = chord_eval(f, 0, crit, &d_unused);
            if (has_root(g_crit, g_near)) {
                *t = solve_between(f, near, g_near, crit, g_crit, dir);
                return 1;
            }
            near = crit;
            g_near = g_crit;
        }
        g_far = chord_eval(f, 0, far, &d_unused);
        if (has_root(g_far, g_near)) {
            *t = solve_between(f, near, g_near, far, g_far, dir);
            return 1;
        }
        near = far;
        g_near = g_far;
    }
    return 0;
}

static void chord_setup(chord_fn_t *f, const snake_bezier_t *bz, snake_vec2_t centre, float r)
{
    fw_bezier_poly(bz, &f->a, &f->b);
    f->q = fw_sub(bz->p0, centre);
    f->r2 = r * r;
}

/* The part [u, v] of a segment lies inside the convex hull of its own three
 * control points B(u), B(u) + (v - u) B'(u) / 2, B(v); if all three are
 * strictly inside the circle, so is the whole part, and it holds no root.
 * A cheap, exact way to skip most segments that cannot hold the answer. */
static int part_inside_circle(const chord_fn_t *f, float u, float v)
{
    const float qx = f->q.x + u * (f->b.x + u * f->a.x), qy = f->q.y + u * (f->b.y + u * f->a.y);
    const float h = 0.5f * (v - u);
    const float mx = qx + h * (f->b.x + 2.0f * u * f->a.x),
                my = qy + h * (f->b.y + 2.0f * u * f->a.y);
    const float ex = f->q.x + v * (f->b.x + v * f->a.x), ey = f->q.y + v * (f->b.y + v * f->a.y);
    return qx * qx + qy * qy < f->r2 && mx * mx + my * my < f->r2 && ex * ex + ey * ey < f->r2;
}

/*
 * The common case, cheaply and still exactly: searching from the near end
 * t_from of a part (inside the circle), the root usually lies about
 * (r - |B(t_from) - c|) / |B'| further on. Newton from that guess finds a
 * root t*; it is *the* nearest one if the part of the curve between t* and
 * t_from holds no other point on the circle. That part's control points are
 * B(t*) (on the circle), B(t_from) and the middle one; if the last two lie
 * strictly inside the circle, the whole part does except B(t*) itself
 * (convex hull in a strictly convex disc). If anything does not hold (no
 * convergence, leaving the segment, a failed certificate) it returns 0 and
 * the full search decides.
 */
static int quick_root(const chord_fn_t *f, float t_from, int dir, float *t)
{
    float d, x;
    int it, ok = 0;
    const float g_from = chord_eval(f, 0, t_from, &d);
    const float sx = f->b.x + 2.0f * t_from * f->a.x, sy = f->b.y + 2.0f * t_from * f->a.y;
    const float speed = sqrtf(sx * sx + sy * sy);
    if (!(speed > 0.0f) || !(g_from < 0.0f)) return 0;
    x = t_from + (dir < 0 ? -1.0f : 1.0f) * (sqrtf(f->r2) - sqrtf(g_from + f->r2)) / speed;
    for (it = 0; it < 6; ++it) {
        float g, dg;
        if (!(x >= 0.0f && x <= 1.0f)) return 0;
        g = chord_eval(f, 0, x, &dg);
        if (fabsf(g) <= 1e-7f * f->r2) {
            ok = 1;
            break;
        }
        if (dg == 0.0f) return 0;
        x -= g / dg;
    }
    if (!ok || (dir < 0 ? !(x < t_from) : !(x > t_from))) return 0;
    {
        const float u = dir < 0 ? x : t_from, h = 0.5f * ((dir < 0 ? t_from : x) - u);
        const float mx = f->q.x + u * (f->b.x + u * f->a.x) + h * (f->b.x + 2.0f * u * f->a.x);
        const float my = f->q.y + u * (f->b.y + u * f->a.y) + h * (f->b.y + 2.0f * u * f->a.y);
        if (!(mx * mx + my * my < f->r2)) return 0;
    }
    *t = x;
    return 1;
}

/* Search without argument checks; c has >= 2 SCPs, s_from in [0, s_max];
 * at_centre says centre = S(s_from). Also returns the point S(*s_out) when
 * p_out is not NULL. */
static int chord_search_raw(const snake_curve_t *c, snake_vec2_t centre, float radius, float s_from,
                            int dir, int at_centre, float *s_out, snake_vec2_t *p_out)
{
    const int nseg = (int)c->count - 1;
    const int step = dir < 0 ? -1 : 1;
    int i = (int)s_from; /* floor: s_from >= 0 (and no libm call) */
    int first = at_centre ? 2 : 1;
    float near; /* parameter of the part's end the search enters from */
    chord_fn_t f;

    if (i > nseg - 1) i = nseg - 1;
    near = s_from - (float)i;
    for (; i >= 0 && i < nseg; i += step) {
        const snake_bezier_t *bz = &c->seg[(c->first + i) % SNAKE_CURVE_CAPACITY];
        const float lo = dir < 0 ? 0.0f : near, hi = dir < 0 ? near : 1.0f;
        float t;
        chord_setup(&f, bz, centre, radius);
        /* cheapest first: no root here (hull), the quick root, the full search */
        if (!part_inside_circle(&f, lo, hi) &&
            (quick_root(&f, near, dir, &t) || segment_search(&f, lo, hi, dir, first, &t))) {
            *s_out = (float)i + t;
            if (p_out != NULL) *p_out = fw_bezier_at(bz, t);
            return 1;
        }
        near = dir < 0 ? 1.0f : 0.0f;
        first = 0;
    }
    return 0;
}

snake_status_t snake_vsnake_chord_search(const snake_curve_t *c, snake_vec2_t centre, float radius,
                                         float s_from, int dir, float *s_out)
{
    if (c == NULL || s_out == NULL) return SNAKE_E_NULL;
    if (!fw_finite2(centre) || !fw_finite(radius) || !fw_finite(s_from)) return SNAKE_E_NONFINITE;
    if (c->count > SNAKE_CURVE_CAPACITY || c->first >= SNAKE_CURVE_CAPACITY) return SNAKE_E_RANGE;
    if (c->count < 2u) return SNAKE_E_EMPTY;
    if (radius <= 0.0f || dir == 0) return SNAKE_E_RANGE;
    if (s_from < 0.0f || s_from > snake_curve_s_max(c)) return SNAKE_E_RANGE;
    return chord_search_raw(c, centre, radius, s_from, dir, 0, s_out, NULL) ? SNAKE_OK
                                                                            : SNAKE_E_NOT_FOUND;
}

/* Point on the ray from `origin` along unit `u` at distance r from `centre`,
 * the farther of the two crossings (|origin - centre| < r, so there is one
 * ahead of the origin). */
static snake_vec2_t ray_point(snake_vec2_t origin, snake_vec2_t u, snake_vec2_t centre, float r)
{
    const snake_vec2_t w = fw_sub(origin, centre);
    const float wu = fw_dot(w, u);
    float disc = wu * wu - fw_dot(w, w) + r * r;
    float k;
    if (disc < 0.0f) disc = 0.0f;
    k = -wu + sqrtf(disc);
    if (k < 0.0f) k = 0.0f;
    return fw_add(origin, fw_scale(u, k));
}

static snake_status_t check_args(const snake_curve_t *c, uint16_t n_links, float link_length,
                                 float s, const snake_vsnake_t *out)
{
    if (c == NULL || out == NULL) return SNAKE_E_NULL;
    if (!fw_finite(link_length) || !fw_finite(s)) return SNAKE_E_NONFINITE;
    if (c->count > SNAKE_CURVE_CAPACITY || c->first >= SNAKE_CURVE_CAPACITY) return SNAKE_E_RANGE;
    if (n_links < 2u || n_links > SNAKE_MAX_LINKS) return SNAKE_E_RANGE;
    if (!(link_length > 0.0f)) return SNAKE_E_RANGE;
    if (c->count < 2u) return SNAKE_E_EMPTY;
    if (s < 0.0f || s > snake_curve_s_max(c)) return SNAKE_E_RANGE;
    return SNAKE_OK;
}

/* Walk from point `from` in direction dir (-1 towards the tail, +1 towards
 * the head), placing points on the curve and then, once it runs out, on the
 * straight extension of its end tangent. */
static void walk(const snake_curve_t *c, snake_vsnake_t *v, int from, int to, int dir)
{
    const float L = v->link_length;
    int k = from;
    snake_scp_t end_scp;
    snake_vec2_t end_dir;

    while (k != to) {
        const int next = k + dir;
        float s;
        if (v->inside[k] &&
            chord_search_raw(c, v->point[k], L, v->s[k], dir, 1, &s, &v->point[next])) {
            v->s[next] = s;
            v->inside[next] = 1u;
            k = next;
            continue;
        }
        break;
    }
    if (k == to) return;

    /* The curve ends: continue on its end tangent, backwards from S(0) or
     * forwards from S(s_max). */
    if (dir < 0) {
        (void)snake_curve_scp(c, 0u, &end_scp);
        end_dir = fw_scale(fw_dir(end_scp.psi + end_scp.alpha), -1.0f);
    } else {
        (void)snake_curve_last(c, &end_scp);
        end_dir = fw_dir(end_scp.psi + end_scp.alpha);
    }
    {
        /* First point off the curve: on the ray, one chord from point k. */
        const int next = k + dir;
        v->point[next] = ray_point(end_scp.p, end_dir, v->point[k], L);
        v->inside[next] = 0u;
        v->s[next] = dir < 0 ? 0.0f : snake_curve_s_max(c);
        k = next;
    }
    while (k != to) {
        const int next = k + dir;
        v->point[next] = fw_add(v->point[k], fw_scale(end_dir, L));
        v->inside[next] = 0u;
        v->s[next] = v->s[k];
        k = next;
    }
}

static float chord_angle(snake_vec2_t from, snake_vec2_t to)
{
    return atan2f(to.y - from.y, to.x - from.x);
}

/*
 * Link and joint angles from the points. Joints off the curve get angle 0
 * (the paper's convention); the points beyond them are then laid straight
 * so that point[], theta[] and phi[] stay consistent with each other.
 * `anchor` is a point index whose two neighbouring links keep their chord
 * angles (the head, or the fixed joint).
 */
static void angles(snake_vsnake_t *v, int anchor)
{
    const int n = (int)v->n_links;
    const float L = v->link_length;
    int i;

    /* Link i (1-based) spans point[i-1] -> point[i]; stored at theta[i-1]. */
    for (i = 1; i <= n; ++i) v->theta[i - 1] = chord_angle(v->point[i - 1], v->point[i]);

    /* Towards the tail from the anchor: an outside joint k forces link k to
     * continue link k+1. */
    for (i = anchor - 1; i >= 1; --i) {
        if (!v->inside[i]) {
            v->theta[i - 1] = v->theta[i];
            v->point[i - 1] = fw_sub(v->point[i], fw_scale(fw_dir(v->theta[i - 1]), L));
        }
    }
    /* Towards the head: an outside joint k forces link k+1 to continue link k. */
    for (i = anchor + 1; i <= n - 1; ++i) {
        if (!v->inside[i]) {
            v->theta[i] = v->theta[i - 1];
            v->point[i + 1] = fw_add(v->point[i], fw_scale(fw_dir(v->theta[i]), L));
        }
    }
    for (i = 1; i <= n - 1; ++i) {
        /* both angles come from atan2f, so the difference is within
         * (-2 pi, 2 pi): one conditional turn wraps it */
        float d = v->theta[i - 1] - v->theta[i];
        if (d > SNAKE_PI) d -= SNAKE_TWO_PI;
        if (d <= -SNAKE_PI) d += SNAKE_TWO_PI;
        v->phi[i - 1] = v->inside[i] ? d : 0.0f;
    }
}

/* Last line of defence: a finite curve cannot give a non-finite point, but
 * if it ever did, the result is marked invalid (n_links = 0) rather than
 * handed on. */
static snake_status_t finish(snake_vsnake_t *v)
{
    int i;
    for (i = 0; i <= (int)v->n_links; ++i) {
        if (!fw_finite2(v->point[i])) break;
    }
    if (i > (int)v->n_links) {
        for (i = 0; i + 1 < (int)v->n_links; ++i) {
            if (!fw_finite(v->phi[i])) break;
        }
        if (i + 1 >= (int)v->n_links) return SNAKE_OK;
    }
    v->n_links = 0u;
    return SNAKE_E_NONFINITE;
}

snake_status_t snake_vsnake_align_head(const snake_curve_t *c, uint16_t n_links, float link_length,
                                       float s_head, snake_vsnake_t *out)
{
    snake_status_t st = check_args(c, n_links, link_length, s_head, out);
    if (st != SNAKE_OK) return st;
    out->n_links = n_links;
    out->link_length = link_length;
    out->s[n_links] = s_head;
    out->inside[n_links] = 1u;
    (void)snake_curve_eval(c, s_head, &out->point[n_links]);
    walk(c, out, (int)n_links, 0, -1);
    angles(out, (int)n_links);
    return finish(out);
}

snake_status_t snake_vsnake_align_joint(const snake_curve_t *c, uint16_t n_links, float link_length,
                                        uint16_t joint, float s_joint, snake_vsnake_t *out)
{
    snake_status_t st = check_args(c, n_links, link_length, s_joint, out);
    if (st != SNAKE_OK) return st;
    if (joint > n_links) return SNAKE_E_RANGE;
    out->n_links = n_links;
    out->link_length = link_length;
    out->s[joint] = s_joint;
    out->inside[joint] = 1u;
    (void)snake_curve_eval(c, s_joint, &out->point[joint]);
    walk(c, out, (int)joint, 0, -1);
    walk(c, out, (int)joint, (int)n_links, 1);
    angles(out, (int)joint);
    return finish(out);
}
