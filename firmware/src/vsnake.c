/*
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
 * search direction and solving the first bracketed one gives exactly the
 * nearest root, never a far one.
 */
#include "snake/vsnake.h"
#include "fw_internal.h"

typedef struct {
    snake_vec2_t a, b, q; /* B(t) - c = q + b t + a t^2 */
    float r2;
} chord_fn_t;

static float chord_f(const chord_fn_t *f, float t)
{
    const float x = f->q.x + t * (f->b.x + t * f->a.x);
    const float y = f->q.y + t * (f->b.y + t * f->a.y);
    return x * x + y * y - f->r2;
}

/* f'(t) / 2 = (B - c) . B' */
static float chord_df(const chord_fn_t *f, float t)
{
    const float x = f->q.x + t * (f->b.x + t * f->a.x);
    const float y = f->q.y + t * (f->b.y + t * f->a.y);
    return x * (f->b.x + 2.0f * t * f->a.x) + y * (f->b.y + 2.0f * t * f->a.y);
}

typedef float (*scalar_fn)(const chord_fn_t *, float);

/* Root of g in [x0, x1] where g(x0), g(x1) differ in sign (or one is 0):
 * Illinois-modified regula falsi, which keeps the bracket and converges
 * superlinearly. Ends at float resolution or after a fixed iteration cap. */
static float bracket_root(scalar_fn g, const chord_fn_t *f, float x0, float x1, float g0, float g1)
{
    int side = 0;
    int it;
    if (g0 == 0.0f) return x0;
    if (g1 == 0.0f) return x1;
    for (it = 0; it < 48; ++it) {
        float x = (x0 * g1 - x1 * g0) / (g1 - g0);
        float gx;
        if (!(x > x0 && x < x1)) x = 0.5f * (x0 + x1); /* guard against round-off */
        if (x1 - x0 <= 1e-7f * (1.0f + fabsf(x))) return x;
        gx = g(f, x);
        if (gx == 0.0f) return x;
        if ((gx < 0.0f) == (g0 < 0.0f)) {
            x0 = x;
            g0 = gx;
            if (side == -1) g1 *= 0.5f;
            side = -1;
        } else {
            x1 = x;
            g1 = gx;
            if (side == 1) g0 *= 0.5f;
            side = 1;
        }
    }
    return 0.5f * (x0 + x1);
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

/*
 * Nearest root of f in [lo, hi] going in direction dir from the far end
 * (dir < 0: the largest root, scanning down from hi; dir > 0: the smallest,
 * scanning up from lo). `skip_start` excludes a root exactly at the starting
 * end (the point we search from). Returns 1 and *t if found.
 */
static int segment_search(const chord_fn_t *f, float lo, float hi, int dir, int skip_start, float *t)
{
    float cuts1[4], cuts2[6];
    int n1 = 0, n2 = 0, k;

    if (!(hi > lo)) return 0;

    /* Roots of f''/2 = 6|a|^2 t^2 + 6 a.b t + |b|^2 + 2 a.q. */
    {
        const float A = 6.0f * fw_dot(f->a, f->a);
        const float B = 6.0f * fw_dot(f->a, f->b);
        const float C = fw_dot(f->b, f->b) + 2.0f * fw_dot(f->a, f->q);
        cuts1[n1++] = lo;
        if (A > 0.0f) {
            const float disc = B * B - 4.0f * A * C;
            if (disc >= 0.0f) {
                const float sq = sqrtf(disc);
                const float qq = -0.5f * (B + (B >= 0.0f ? sq : -sq));
                if (qq != 0.0f) {
                    add_cut(cuts1, &n1, qq / A, lo, hi);
                    add_cut(cuts1, &n1, C / qq, lo, hi);
                } else {
                    add_cut(cuts1, &n1, 0.0f, lo, hi);
                }
            }
        }
        cuts1[n1++] = hi;
    }

    /* Roots of f' on each piece where it is monotone. */
    cuts2[n2++] = lo;
    for (k = 0; k + 1 < n1; ++k) {
        const float x0 = cuts1[k], x1 = cuts1[k + 1];
        const float g0 = chord_df(f, x0), g1 = chord_df(f, x1);
        if ((g0 < 0.0f && g1 > 0.0f) || (g0 > 0.0f && g1 < 0.0f)) {
            add_cut(cuts2, &n2, bracket_root(chord_df, f, x0, x1, g0, g1), lo, hi);
        }
    }
    cuts2[n2++] = hi;

    /* f is monotone on each piece: the first piece (in the search direction)
     * whose ends differ in sign holds the root we want. */
    if (dir < 0) {
        float g1 = chord_f(f, cuts2[n2 - 1]);
        if (g1 == 0.0f && !skip_start) {
            *t = cuts2[n2 - 1];
            return 1;
        }
        for (k = n2 - 2; k >= 0; --k) {
            const float g0 = chord_f(f, cuts2[k]);
            if ((g0 <= 0.0f && g1 > 0.0f) || (g0 >= 0.0f && g1 < 0.0f)) {
                *t = bracket_root(chord_f, f, cuts2[k], cuts2[k + 1], g0, g1);
                return 1;
            }
            g1 = g0;
        }
    } else {
        float g0 = chord_f(f, cuts2[0]);
        if (g0 == 0.0f && !skip_start) {
            *t = cuts2[0];
            return 1;
        }
        for (k = 1; k < n2; ++k) {
            const float g1 = chord_f(f, cuts2[k]);
            if ((g1 <= 0.0f && g0 > 0.0f) || (g1 >= 0.0f && g0 < 0.0f)) {
                *t = bracket_root(chord_f, f, cuts2[k - 1], cuts2[k], g0, g1);
                return 1;
            }
            g0 = g1;
        }
    }
    return 0;
}

static void chord_setup(chord_fn_t *f, const snake_bezier_t *bz, snake_vec2_t centre, float r)
{
    fw_bezier_poly(bz, &f->a, &f->b);
    f->q = fw_sub(bz->p0, centre);
    f->r2 = r * r;
}

/* Search without argument checks; c has >= 2 SCPs, s_from in [0, s_max]. */
static int chord_search_raw(const snake_curve_t *c, snake_vec2_t centre, float radius,
                            float s_from, int dir, float *s_out)
{
    const int nseg = (int)c->count - 1;
    int i = (int)floorf(s_from);
    float t_from;
    chord_fn_t f;

    if (i > nseg - 1) i = nseg - 1;
    t_from = s_from - (float)i;
    if (dir < 0) {
        float hi = t_from;
        int first = 1;
        for (; i >= 0; --i) {
            float t;
            chord_setup(&f, &c->seg[(c->first + i) % SNAKE_CURVE_CAPACITY], centre, radius);
            if (segment_search(&f, 0.0f, hi, -1, first, &t)) {
                *s_out = (float)i + t;
                return 1;
            }
            hi = 1.0f;
            first = 0;
        }
    } else {
        float lo = t_from;
        int first = 1;
        for (; i < nseg; ++i) {
            float t;
            chord_setup(&f, &c->seg[(c->first + i) % SNAKE_CURVE_CAPACITY], centre, radius);
            if (segment_search(&f, lo, 1.0f, 1, first, &t)) {
                *s_out = (float)i + t;
                return 1;
            }
            lo = 0.0f;
            first = 0;
        }
    }
    return 0;
}

snake_status_t snake_vsnake_chord_search(const snake_curve_t *c, snake_vec2_t centre,
                                         float radius, float s_from, int dir, float *s_out)
{
    if (c == NULL || s_out == NULL) return SNAKE_E_NULL;
    if (!fw_finite2(centre) || !fw_finite(radius) || !fw_finite(s_from)) return SNAKE_E_NONFINITE;
    if (c->count > SNAKE_CURVE_CAPACITY || c->first >= SNAKE_CURVE_CAPACITY) return SNAKE_E_RANGE;
    if (c->count < 2u) return SNAKE_E_EMPTY;
    if (radius <= 0.0f || dir == 0) return SNAKE_E_RANGE;
    if (s_from < 0.0f || s_from > snake_curve_s_max(c)) return SNAKE_E_RANGE;
    return chord_search_raw(c, centre, radius, s_from, dir, s_out) ? SNAKE_OK : SNAKE_E_NOT_FOUND;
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
        if (v->inside[k] && chord_search_raw(c, v->point[k], L, v->s[k], dir, &s)) {
            v->s[next] = s;
            v->inside[next] = 1u;
            (void)snake_curve_eval(c, s, &v->point[next]);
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
        v->phi[i - 1] = v->inside[i] ? snake_wrap_angle(v->theta[i - 1] - v->theta[i]) : 0.0f;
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

snake_status_t snake_vsnake_align_head(const snake_curve_t *c, uint16_t n_links,
                                       float link_length, float s_head, snake_vsnake_t *out)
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

snake_status_t snake_vsnake_align_joint(const snake_curve_t *c, uint16_t n_links,
                                        float link_length, uint16_t joint, float s_joint,
                                        snake_vsnake_t *out)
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
