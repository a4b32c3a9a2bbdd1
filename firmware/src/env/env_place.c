/* SPDX-License-Identifier: MIT
 * env_place.c - SCP placement from the map of the environment-adaptive
 * generator (envmap.h section 3): the candidates, the path check, the choice,
 * and the gait entries written from it or from the base gait.
 */
#include "env_internal.h"

#include <stddef.h>

#define ENV_MAX_BETA 1.3962634f /* 80 deg: steepest crossing tangent */

/* Squared distance from q to the segment a-b. */
static float seg_dist2(snake_vec2_t q, snake_vec2_t a, snake_vec2_t b)
{
    const snake_vec2_t ab = fw_sub(b, a), aq = fw_sub(q, a);
    const float l2 = fw_dot(ab, ab);
    float u = l2 > 0.0f ? fw_dot(aq, ab) / l2 : 0.0f;
    snake_vec2_t d;
    u = u < 0.0f ? 0.0f : (u > 1.0f ? 1.0f : u);
    d = fw_v2(aq.x - u * ab.x, aq.y - u * ab.y);
    return fw_dot(d, d);
}

/* 1 if the path L -> M -> P keeps every obstacle but `skip` at r + r_link
 * (the target itself: its clearance, less 1 cm, from L -> M in apex mode;
 * in flank mode the curve touches its clearance circle at M only). */
static int path_clear(const snake_env_t *e, snake_vec2_t L, snake_vec2_t M, snake_vec2_t P,
                      int16_t skip)
{
    /* each segment's bounding circle (centre, half length + 1 mm): an
     * obstacle outside both by its clearance cannot block, so the exact
     * distances are only taken near the path (same verdicts) */
    const snake_vec2_t c1 = fw_v2(0.5f * (L.x + M.x), 0.5f * (L.y + M.y));
    const snake_vec2_t c2 = fw_v2(0.5f * (M.x + P.x), 0.5f * (M.y + P.y));
    const float h1 = 0.5f * fw_norm(fw_sub(M, L)) + 1e-3f;
    const float h2 = 0.5f * fw_norm(fw_sub(P, M)) + 1e-3f;
    uint16_t j;
    for (j = 0; j < e->map.n; ++j) {
        const snake_env_obst_t *o = &e->map.obst[j];
        float need = o->r + e->cfg.r_link - e->cfg.slack, a1, a2;
        if ((int16_t)j == skip) {
            need -= e->cfg.press + 0.01f;
            if (!e->cfg.at_flank && seg_dist2(o->c, L, M) < need * need) return 0;
            continue;
        }
        a1 = fabsf(need) + h1;
        a2 = fabsf(need) + h2;
        if (fw_dot(fw_sub(o->c, c1), fw_sub(o->c, c1)) > a1 * a1 &&
            fw_dot(fw_sub(o->c, c2), fw_sub(o->c, c2)) > a2 * a2) {
            continue;
        }
        if (seg_dist2(o->c, L, M) < need * need || seg_dist2(o->c, M, P) < need * need) return 0;
    }
    return 1;
}

/* A placement: the crossing SCP M (curve angle beta from the frame), the
 * apex P after it, the lateral direction of the crossing (+1 towards the
 * left), and the sort key (forward distance). */
typedef struct {
    snake_vec2_t M, P;
    float beta, key, dir;
    int16_t obst;
} place_t;

/* Flank mode: the crossing (*ma, *mh in the frame) that passes the obstacle
 * at (a, h) on side `side` at the clearance, normal to its tangent beta
 * (twice the slope of the chord L -> M, found by two fixed-point passes);
 * 0 if the apex step is out of the windows by more than the clearance. */
static int flank_crossing(const snake_env_config_t *cfg, float a, float h, float side, float clear,
                          float *ma, float *mh)
{
    /* |ma - a| and |side mh - side h| stay within |clear| (below): out of
     * the windows by more than that, no need for the iteration */
    const float ac = fabsf(clear) + 1e-4f;
    float beta;
    int it;
    if (2.0f * (a + ac) < cfg->adv_min || 2.0f * (a - ac) > cfg->adv_max ||
        2.0f * (side * h + ac) < cfg->lat_min || 2.0f * (side * h - ac) > cfg->lat_max) {
        return 0;
    }
    *ma = a;
    *mh = h - side * clear;
    for (it = 0; it < 2; ++it) {
        beta = env_clamp(atan2f(2.0f * *mh, *ma), -ENV_MAX_BETA, ENV_MAX_BETA);
        *ma = a + side * clear * sinf(beta);
        *mh = h - side * clear * cosf(beta);
    }
    return 1;
}

/* Obstacle i on side `side` (+1: on the left of the curve) from the last
 * SCP L in the frame f (envmap.h): 1 and *pl if it qualifies, *blocked := 1
 * for a blocked path. Flank mode: flank_crossing, and the apex is M's mirror
 * of L; apex mode: the apex is beside the obstacle and the crossing
 * half-way, beta twice the chord's slope. */
static int candidate(const snake_env_t *e, uint16_t i, float side, snake_vec2_t L, snake_vec2_t f,
                     const place_t *beat, place_t *pl, int *blocked)
{
    const snake_env_obst_t *o = &e->map.obst[i];
    const snake_vec2_t n = env_left(f), rel = fw_sub(o->c, L);
    const float clear = o->r + e->cfg.r_link - e->cfg.press;
    const float a = fw_dot(rel, f), h = fw_dot(rel, n);
    float ma, mh, dir;
    if (e->cfg.at_flank) {
        if (!flank_crossing(&e->cfg, a, h, side, clear, &ma, &mh)) return 0;
        dir = side;
    } else {
        ma = 0.5f * a;
        mh = 0.5f * (h - side * clear);
        dir = -side;
    }
    /* windows on the apex step (2 ma, 2 mh), as for the gait's own */
    if (2.0f * ma < -e->cfg.behind || 2.0f * ma > e->cfg.adv_max) return 0;
    if (2.0f * ma < e->cfg.adv_min) return 0;
    if (2.0f * dir * mh < e->cfg.lat_min || 2.0f * dir * mh > e->cfg.lat_max) return 0;
    /* not nearer than the best so far (its key is ma): it could not win, so
     * its path is not checked (nor counted in refused_gaps) */
    if (beat != NULL && !(ma < beat->key)) return 0;
    pl->M = fw_v2(L.x + ma * f.x + mh * n.x, L.y + ma * f.y + mh * n.y);
    pl->P = fw_v2(L.x + 2.0f * (ma * f.x + mh * n.x), L.y + 2.0f * (ma * f.y + mh * n.y));
    if (!path_clear(e, L, pl->M, pl->P, (int16_t)i)) {
        *blocked = 1;
        return 0;
    }
    pl->beta = env_clamp(atan2f(2.0f * mh, ma), -ENV_MAX_BETA, ENV_MAX_BETA);
    pl->key = ma;
    pl->dir = dir;
    pl->obst = (int16_t)i;
    return 1;
}

/* Nearest qualifying obstacle whose crossing turns the other way from the
 * last; *blocked counts refusals. */
static int choose(const snake_env_t *e, snake_vec2_t L, float psi, place_t *best, uint32_t *blocked)
{
    const snake_vec2_t f = fw_dir(psi);
    int found = 0;
    uint16_t i;
    int sd;
    for (i = 0; i < e->map.n; ++i) {
        for (sd = -1; sd <= 1; sd += 2) {
            place_t pl;
            int bl = 0;
            const float dir = e->cfg.at_flank ? (float)sd : (float)-sd;
            if (e->place.last_side != 0 && (float)e->place.last_side == dir)
                continue; /* alternate */
            if (candidate(e, i, (float)sd, L, f, found ? best : NULL, &pl, &bl)) {
                found = 1;
                *best = pl;
            }
            *blocked += (uint32_t)bl;
        }
    }
    return found;
}

/* psi of the next SCP, as the directional controller (18) will make it. */
static float next_psi(const snake_env_t *e, float last_psi, float theta_bar, float theta_ref)
{
    const float err = env_wrap(theta_ref - theta_bar);
    const float psi = e->mg.cfg.dir_mode == SNAKE_DIR_RELATIVE ? last_psi + e->mg.cfg.k_theta * err
                                                               : e->mg.cfg.k_theta * err;
    return env_wrap(psi);
}

snake_status_t snake_env_choose(const snake_env_t *e, const snake_scp_t *last, float psi,
                                snake_vec2_t *apex, int16_t *obst)
{
    place_t pl;
    uint32_t bl = 0u;
    if (e == NULL || last == NULL || apex == NULL || obst == NULL) return SNAKE_E_NULL;
    if (!fw_finite(psi) || snake_scp_check(last) != SNAKE_OK) return SNAKE_E_NONFINITE;
    if (env_state_check(e) != SNAKE_OK) return SNAKE_E_RANGE;
    if (!choose(e, last->p, psi, &pl, &bl)) return SNAKE_E_NOT_FOUND;
    *apex = pl.P;
    *obst = pl.obst;
    return SNAKE_OK;
}

/* Writes gait entry k as the SCP at stored point P with curve angle alpha,
 * relative to the last SCP (its frame gives dx, dy). */
static void write_entry(snake_env_t *e, uint16_t k, const snake_scp_t *last, snake_vec2_t P,
                        float alpha)
{
    const snake_vec2_t f = env_map_dir(e, last->psi), n = env_left(f), rel = fw_sub(P, last->p);
    e->mg.gait.dx[k] = fw_dot(rel, f);
    e->mg.gait.dy[k] = fw_dot(rel, n);
    e->mg.gait.alpha[k] = alpha;
}

/* Gait entry k := base entry kb (lateral step scaled while searching). */
static void copy_base(snake_env_t *e, uint16_t k, uint8_t kb)
{
    const float g = env_quiet(e) ? e->cfg.search_gain : 1.0f;
    kb = (uint8_t)(kb % 4u);
    e->mg.gait.dx[k] = g * e->base.dx[kb];
    e->mg.gait.dy[k] = g * e->base.dy[kb];
    e->mg.gait.alpha[k] = e->base.alpha[kb];
}

/* The base crossing that keeps the sides alternating after the last one
 * (0 turns left, 2 right), or entry k itself when there was none. */
static uint8_t fallback_crossing(const snake_env_t *e, uint16_t k)
{
    const int8_t s = e->place.last_side;
    return (uint8_t)(s < 0 ? 0u : (s > 0 ? 2u : k));
}

/* 0 when no SCP can be appended in a tick of dt: the head at s_head is
 * further from the newest SCP than twice the tick's arc v_shape dt plus
 * 1 cm (a chord is never longer than its arc; the margin covers the walk's
 * midpoint step and quadrature). 1 otherwise, or when unsure. */
static int may_append(const snake_env_t *e, const snake_scp_t *last, float dt)
{
    const float reach = 2.0f * e->mg.cfg.v_shape * dt + 0.01f;
    snake_vec2_t h, d;
    if (snake_curve_eval(&e->mg.curve, e->mg.s_head, &h) != SNAKE_OK) return 1;
    d = fw_sub(last->p, h);
    return !(fw_dot(d, d) > reach * reach);
}

void env_place_plan(snake_env_t *e, float dt, float theta_bar, float theta_ref, float *dir)
{
    snake_env_place_t *p = &e->place;
    const uint16_t k = e->mg.gait_next;
    snake_scp_t last;
    float psi;
    e->mg.gait = e->base;
    if (snake_curve_last(&e->mg.curve, &last) != SNAKE_OK) return;
    psi = next_psi(e, last.psi, theta_bar, theta_ref);
    if ((k & 1u) == 0u) { /* crossing: pick the next obstacle */
        place_t pl;
        /* searching, or advancing with weak contacts (section 6: the ground, not
         * the pegs, propels): the map is not used */
        const int searching =
            (e->cfg.search_gain > 1.0f && env_quiet(e)) ||
            (env_going(e) && e->cfg.escape_force > 0.0f && e->tick.force_lp < e->cfg.escape_force);
        p->have_target = 0u;
        p->target_obst = -1;
        /* a crossing is only read when the tick appends it (else it is
         * chosen afresh next tick): the base entry stands, nothing chosen */
        if (!searching && !may_append(e, &last, dt)) return;
        if (searching || !choose(e, last.p, psi, &pl, &p->refused_gaps)) {
            p->fb_k = fallback_crossing(e, k);
            copy_base(e, k, p->fb_k);
            return;
        }
        write_entry(e, k, &last, pl.M, pl.beta);
        p->target = pl.P;
        p->target_obst = pl.obst;
        *dir = pl.dir;
    } else if (p->have_target) { /* apex, tangent along the frame */
        write_entry(e, k, &last, p->target, 0.0f);
    } else {
        copy_base(e, k, (uint8_t)(p->fb_k + 1u));
    }
}

void env_place_unplan(snake_env_t *e, uint16_t k)
{
    e->mg.gait.dx[k] = e->base.dx[k];
    e->mg.gait.dy[k] = e->base.dy[k];
    e->mg.gait.alpha[k] = e->base.alpha[k];
}

void env_place_refused(snake_env_t *e, uint16_t k)
{
    snake_env_place_t *p = &e->place;
    p->refused_plans++;
    p->target_obst = -1;
    p->have_target = 0u;
    if ((k & 1u) == 0u) {
        p->fb_k = fallback_crossing(e, k);
        copy_base(e, k, p->fb_k);
    } else { /* the apex after the planned crossing: that of the gait's crossing turning the
                same way */
        p->fb_k = (uint8_t)(p->last_side > 0 ? 0u : 2u);
        copy_base(e, k, (uint8_t)(p->fb_k + 1u));
    }
}

void env_place_commit(snake_env_t *e, uint16_t k, float dir, int appended)
{
    snake_env_place_t *p = &e->place;
    if (!appended) {
        if ((k & 1u) == 0u) p->have_target = 0u; /* chosen afresh next tick */
        return;
    }
    if ((k & 1u) == 0u) { /* the crossing went in: commit its target */
        p->have_target = (uint8_t)(p->target_obst >= 0 && dir != 0.0f);
        if (p->have_target) p->last_side = (int8_t)dir;
        return;
    }
    if (p->have_target) {
        p->placed++;
    } else {
        p->fallbacks++;
        /* the gait's crossing 0 turns left, 2 right */
        p->last_side = (int8_t)((p->fb_k % 4u) == 0u ? 1 : -1);
    }
    p->have_target = 0u;
}
