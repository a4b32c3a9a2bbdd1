/* SPDX-License-Identifier: MIT
 * env_map.c - the bounded obstacle map of the environment-adaptive generator
 * (envmap.h section 1): merging, eviction at capacity, recentring.
 */
#include "env_internal.h"

#include <stddef.h>
#include <string.h>

/* The map follows the curve when it is recentred (stored = global - origin). */
void env_map_sync(snake_env_t *e)
{
    const snake_vec2_t o = e->mg.curve.origin;
    const snake_vec2_t d = fw_sub(e->map.origin, o);
    uint16_t i;
    if (d.x == 0.0f && d.y == 0.0f) return;
    for (i = 0; i < e->map.n; ++i) {
        e->map.obst[i].c.x += d.x;
        e->map.obst[i].c.y += d.y;
    }
    e->place.target.x += d.x;
    e->place.target.y += d.y;
    e->map.origin = o;
}

/* (env_internal.h) */
snake_vec2_t env_map_dir(snake_env_t *e, float psi)
{
    uint32_t a, b;
    memcpy(&a, &psi, sizeof a);
    memcpy(&b, &e->map.dir_psi, sizeof b);
    if (a != b) {
        e->map.dir = fw_dir(psi);
        e->map.dir_psi = psi;
    }
    return e->map.dir;
}

/* Where the head is going: the newest SCP and its frame (the stored origin
 * along +x without one). */
static void head_frame(snake_env_t *e, snake_vec2_t *p, snake_vec2_t *f)
{
    snake_scp_t last;
    if (snake_curve_last(&e->mg.curve, &last) != SNAKE_OK) {
        *p = fw_v2(0.0f, 0.0f);
        *f = fw_v2(1.0f, 0.0f);
        return;
    }
    *p = last.p;
    *f = env_map_dir(e, last.psi);
}

/* Eviction order for an entry a metres ahead of the newest SCP (negative:
 * behind): everything behind goes first, the furthest behind first; then
 * the furthest ahead. */
static float evict_key(float a)
{
    return a < 0.0f ? 1.0e6f - a : a;
}

/* An observation within merge_dist of entry o (envmap.h). */
static void merge(snake_env_obst_t *o, snake_vec2_t c, float r, uint8_t from_contact)
{
    if (o->from_contact && !from_contact) { /* a seen obstacle beats a felt one */
        o->c = c;
        o->r = r;
        o->from_contact = 0u;
    } else if (from_contact == o->from_contact) {
        /* halves first: the same mean, without overflow near FLT_MAX */
        o->c = fw_v2(0.5f * o->c.x + 0.5f * c.x, 0.5f * o->c.y + 0.5f * c.y);
        o->r = r > o->r ? r : o->r;
    }
}

/* The key of an entry at o in the eviction order of head frame hp, hf. */
static float key_at(snake_vec2_t o, snake_vec2_t hp, snake_vec2_t hf)
{
    return evict_key(fw_dot(fw_sub(o, hp), hf));
}

/* (env_internal.h) */
void env_map_run_moved(const snake_env_t *e, env_evict_t *ev, uint16_t i)
{
    if (ev->valid) ev->key[i] = key_at(e->map.obst[i].c, ev->hp, ev->hf);
}

void env_map_insert(snake_env_t *e, snake_vec2_t c, float r, uint8_t from_contact)
{
    env_map_insert_run(e, c, r, from_contact, NULL);
}

/* The first entry within md of c (md2 = md^2), or n for none. */
static uint16_t merge_index(const snake_env_map_t *m, uint16_t n, snake_vec2_t c, float md,
                            float md2)
{
    uint16_t i;
    for (i = 0; i < n; ++i) {
        const float dx = m->obst[i].c.x - c.x;
        /* |dx| >= md gives dx^2 + dy^2 >= md^2 in floats too (rounding is
         * monotone): the same verdict without the squares */
        if (!(fabsf(dx) >= md)) {
            const float dy = m->obst[i].c.y - c.y;
            if (dx * dx + dy * dy < md2) return i;
        }
    }
    return n;
}

/* (env_internal.h) */
void env_map_insert_run(snake_env_t *e, snake_vec2_t c, float r, uint8_t from_contact,
                        env_evict_t *ev)
{
    snake_env_map_t *m = &e->map;
    const float md = e->cfg.merge_dist;
    const uint16_t n = m->n;
    const uint16_t j = merge_index(m, n, c, md, md * md);
    snake_vec2_t hp, hf;
    uint16_t i, worst = 0u;
    float worst_a, a;
    if (j < n) {
        merge(&m->obst[j], c, r, from_contact);
        if (ev != NULL && ev->valid) ev->key[j] = key_at(m->obst[j].c, ev->hp, ev->hf);
        return;
    }
    if (n < SNAKE_ENV_MAP_CAPACITY) {
        m->obst[n].c = c;
        m->obst[n].r = r;
        m->obst[n].from_contact = from_contact;
        m->n++;
        return;
    }
    /* a full map and no merge: the eviction order, the furthest first (the
     * lowest index among equals), from the run's keys */
    if (ev != NULL && ev->valid) {
        hp = ev->hp;
        hf = ev->hf;
        worst_a = ev->key[0];
        for (i = 1u; i < n; ++i) {
            if (ev->key[i] > worst_a) {
                worst_a = ev->key[i];
                worst = i;
            }
        }
    } else {
        head_frame(e, &hp, &hf);
        worst_a = 0.0f;
        for (i = 0; i < n; ++i) {
            a = key_at(m->obst[i].c, hp, hf);
            if (ev != NULL) ev->key[i] = a;
            if (i == 0u || a > worst_a) {
                worst_a = a;
                worst = i;
            }
        }
        if (ev != NULL) {
            ev->hp = hp;
            ev->hf = hf;
            ev->valid = 1u;
        }
    }
    a = key_at(c, hp, hf);
    if (a >= worst_a) return; /* the new one would go first */
    if (e->place.target_obst == (int16_t)worst) e->place.target_obst = -1;
    m->obst[worst].c = c;
    m->obst[worst].r = r;
    m->obst[worst].from_contact = from_contact;
    if (ev != NULL) ev->key[worst] = a;
}

snake_status_t snake_env_observe(snake_env_t *e, float x, float y, float r)
{
    if (e == NULL) return SNAKE_E_NULL;
    if (!fw_finite(x) || !fw_finite(y) || !fw_finite(r)) return SNAKE_E_NONFINITE;
    if (r < 0.0f || r > 10.0f || env_state_check(e) != SNAKE_OK) return SNAKE_E_RANGE;
    if (e->body.on && (fabsf(x) > 1.0e6f || fabsf(y) > 1.0e6f)) return SNAKE_E_RANGE; /* T(x, y) */
    env_map_sync(e);
    env_map_insert(e, env_body_point(e, x, y), r, 0u);
    return SNAKE_OK;
}
