/* SPDX-License-Identifier: MIT
 * motion_walk.h - the head's walk along the curve, one body for the planar
 * generator (motion.c) and the 3-D one (3d/motion3d.c). Not part of the
 * public API, and no include guard: each of the two sources includes it once,
 * after it has defined
 *   FW_WALK_MG, FW_WALK_SEG, FW_WALK_DRY  the generator's and the segment's
 *                            type, and that of the walk's state (below), and
 *   the static functions
 *   float walk_speed(const FW_WALK_SEG *g, float t)          |B'(t)|
 *   float walk_arc(const FW_WALK_SEG *g, float t0, float t1) arc length
 *   float walk_s_max(const FW_WALK_MG *mg, const FW_WALK_DRY *w)  the curve's end
 *   const FW_WALK_SEG *walk_segment(const FW_WALK_MG *mg, const FW_WALK_DRY *w, uint16_t i)
 *   snake_status_t check_room(const FW_WALK_MG *mg, float dist)
 *   snake_status_t walk_grow(FW_WALK_MG *mg, FW_WALK_DRY *w, float *s, float theta_bar,
 *                            float theta_ref)
 *       the next SCP at the curve's end (trimming first when the ring is
 *       full; *s, the head's parameter, shifted by the SCPs dropped)
 * It defines advance_in_segment and advance_head.
 *
 * A tick is all or nothing: advance_head runs first as a dry run
 * (w->on_mg = 0), which changes nothing in mg: walk_grow makes each new SCP and its
 * segment in *w only (the trim too, as a shift of the numbering and of the
 * coordinates), and walk_segment and walk_s_max see the curve as it would
 * be. A refusal there is the tick's. A dry run that appended nothing has the
 * head's parameter already, one that appended one SCP is committed as it is;
 * otherwise the same walk runs again on mg (w->on_mg = 1), where walk_grow makes
 * each SCP by the same code on the same numbers, so it cannot fail where the
 * dry run passed.
 */

/* Parameter t in [t0, 1] of segment g at arc length `dist` past t0, where
 * dist < arc(t0, 1). Newton on the arc length, kept inside its bracket. */
static FW_COLD float advance_in_segment(const FW_WALK_SEG *g, float t0, float dist)
{
    float lo = t0, hi = 1.0f, t;
    int it;
    const float speed0 = walk_speed(g, t0);
    t = speed0 > 0.0f ? t0 + dist / speed0 : 0.5f * (t0 + 1.0f);
    for (it = 0; it < 12; ++it) {
        float e, de;
        if (!(t > lo && t < hi)) t = 0.5f * (lo + hi);
        e = walk_arc(g, t0, t) - dist;
        if (e > 0.0f)
            hi = t;
        else
            lo = t;
        de = walk_speed(g, t);
        if (fabsf(e) <= 1e-7f * (dist + 1e-3f)) break;
        t = de > 0.0f ? t - e / de : 0.5f * (lo + hi);
    }
    return t < t0 ? t0 : (t > 1.0f ? 1.0f : t);
}

/* The head's new parameter after `dist` metres from mg->s_head along the
 * curve, appending gait SCPs at its end (the first append after check_room).
 * Nothing in mg changes before check_room has passed. */
static snake_status_t advance_head(FW_WALK_MG *mg, FW_WALK_DRY *w, float dist, float theta_bar,
                                   float theta_ref, float *s_out)
{
    snake_status_t st;
    float s = mg->s_head;
    int checked = 0;
    uint16_t guard;

    for (guard = 0; guard <= SNAKE_CURVE_CAPACITY; ++guard) {
        const FW_WALK_SEG *g;
        float t0, rem;
        uint16_t seg;
        if (s >= walk_s_max(mg, w)) {
            if (!checked) {
                st = check_room(mg, dist);
                if (st != SNAKE_OK) return st;
                checked = 1;
            }
            st = walk_grow(mg, w, &s, theta_bar, theta_ref);
            if (st != SNAKE_OK) return st;
        }
        seg = (uint16_t)floorf(s);
        t0 = s - (float)seg;
        g = walk_segment(mg, w, seg);
        /* The usual tick moves the head a millimetre or two inside one
         * segment: a midpoint step on ds/dt = v / |B'| is exact to
         * O(step^3) there and needs no arc-length quadrature. Only for
         * steps of less than 1/8 of the segment's parameter: for long ones
         * the estimate can land anywhere. */
        {
            const float sp0 = walk_speed(g, t0);
            if (dist < 0.125f * sp0) {
                const float sp_mid = walk_speed(g, t0 + 0.5f * dist / sp0);
                const float t1 = sp_mid > 0.0f ? t0 + dist / sp_mid : 2.0f;
                if (t1 < 1.0f) {
                    *s_out = (float)seg + t1;
                    return SNAKE_OK;
                }
            }
        }
        rem = walk_arc(g, t0, 1.0f);
        if (dist < rem) {
            *s_out = (float)seg + advance_in_segment(g, t0, dist);
            return SNAKE_OK;
        }
        dist -= rem;
        s = (float)(seg + 1u);
    }
    return SNAKE_E_RANGE; /* unreachable after check_room: each pass consumes one segment */
}
