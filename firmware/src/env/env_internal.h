/* SPDX-License-Identifier: MIT
 * env_internal.h - what the jobs of the environment-adaptive generator
 * (envmap.h, one source each in firmware/src/env/) share. Not part of the
 * public API; no argument checks below: the public functions check first.
 */
#ifndef SNAKE_ENV_INTERNAL_H
#define SNAKE_ENV_INTERNAL_H

#include "snake/envmap.h"
#include "../fw_internal.h"

static inline float env_clamp(float v, float lo, float hi)
{
    return v < lo ? lo : (v > hi ? hi : v);
}

/* d turned a quarter to the left. */
static inline snake_vec2_t env_left(snake_vec2_t d)
{
    return fw_v2(-d.y, d.x);
}

/* An angle folded into [-pi, pi] through its sine and cosine: the form the
 * placement and the escape take for the heading error and the frame. */
static inline float env_wrap(float a)
{
    return atan2f(sinf(a), cosf(a));
}

/* 1 while the body has felt nothing for search_ticks ticks. */
static inline int env_quiet(const snake_env_t *e)
{
    return e->tick.quiet_ticks >= e->cfg.search_ticks;
}

/* 1 while the real body's estimate advances at go_speed or faster
 * (envmap.h section 6): no escape then. */
static inline int env_going(const snake_env_t *e)
{
    return e->body.on && e->body.cfg.go_speed > 0.0f && e->body.go >= e->body.cfg.go_speed;
}

/* SNAKE_E_RANGE for a state corrupted behind the API: a count or an index
 * the jobs index their arrays with (the map's and the scan's counts, the
 * gait entry due next) outside its range. Every public function that
 * reads them checks this first (envmap.c). */
snake_status_t env_state_check(const snake_env_t *e);

/* --- the map (env_map.c) --- */

/* Moves the map and the placement's target with a recentred curve. */
void env_map_sync(snake_env_t *e);
/* (cos psi, sin psi), from the map's cache when psi is the angle it holds
 * (bit for bit), else computed and cached: the same value either way. */
snake_vec2_t env_map_dir(snake_env_t *e, float psi);

/* Inserts c (stored coordinates) with merging and eviction (envmap.h). */
void env_map_insert(snake_env_t *e, snake_vec2_t c, float r, uint8_t from_contact);

/* A run of inserts into a full map (the tick's contacts, a scan's
 * observations) takes the eviction order's head frame and each entry's key
 * once: env_map_insert_run (ev NULL: env_map_insert) keeps them with the
 * entries it merges and replaces, env_map_run_moved with an entry the
 * caller moves in between; nothing else may move an entry or append an SCP
 * during the run. The same results as env_map_insert, call for call. A run
 * starts with valid = 0. */
typedef struct {
    uint8_t valid;                     /* 1: hp, hf and key[0 .. n - 1] hold */
    snake_vec2_t hp, hf;               /* the newest SCP and its direction */
    float key[SNAKE_ENV_MAP_CAPACITY]; /* each entry's key in the eviction order */
} env_evict_t;
void env_map_insert_run(snake_env_t *e, snake_vec2_t c, float r, uint8_t from_contact,
                        env_evict_t *ev);
void env_map_run_moved(const snake_env_t *e, env_evict_t *ev, uint16_t i);

/* --- the placement (env_place.c) --- */

/* Writes the gait entry due next from the map (or the base gait's) into
 * e->mg.gait, the rest of it the base gait; *dir := the lateral direction of
 * a planned crossing (left unchanged otherwise). A crossing is chosen from
 * the map only on a tick of dt (s) that may append it (the head within
 * 2 v_shape dt + 1 cm of the newest SCP); on the others the base entry
 * stands, as the crossing would be chosen afresh before it is used. */
void env_place_plan(snake_env_t *e, float dt, float theta_bar, float theta_ref, float *dir);

/* Gait entry k := the base gait's again: after env_place_plan (and
 * env_place_refused), which write entry k alone, the whole gait is the base. */
void env_place_unplan(snake_env_t *e, uint16_t k);

/* The plan for gait entry k was refused by the curve: drop it and write the
 * base gait's entry that keeps the sides alternating (into entry k alone). */
void env_place_refused(snake_env_t *e, uint16_t k);

/* After a tick that stepped gait entry k: commit the plan (crossing
 * appended, with the lateral direction dir of a planned one, 0 for none) or
 * count the apex (appended), or drop an unused crossing target. */
void env_place_commit(snake_env_t *e, uint16_t k, float dir, int appended);

/* --- the contacts' reaction (env_react.c) --- */

/* Adds the low-passed contact feedback to the references and clears the
 * tick's feedback. */
void env_react_feedback(snake_env_t *e, float dt, float *phi_ref, uint16_t n_joints);

/* The escape's weight, time and share of the references. */
void env_react_escape(snake_env_t *e, float dt, float theta_bar, float theta_ref, float *phi_ref,
                      uint16_t n_joints);

/* --- the scan (env_scan.c) --- */

/* Moves the head back along the curve by arc metres (forward for arc < 0),
 * s_head kept in [0, s_max]; returns the metres moved. */
float env_scan_move_head(snake_env_t *e, float arc);

/* --- the pose (env_pose.c) --- */

/* snake_pose_update without its checks of p and *in, for inputs
 * snake_pose_check has accepted and nothing has changed since (the same
 * result and status; env_body_tick after env_body_check). */
snake_status_t env_pose_update_checked(snake_pose_t *p, const snake_pose_input_t *in);

/* --- the real body (env_body.c) --- */

/* A contact reported with the body on: into the tick's list for the pose
 * (s clamped to the link, force to the pose's bound; beyond the list's
 * capacity dropped). */
void env_body_record(snake_env_t *e, uint16_t link, float s, float side, float force);

/* A point (x, y) of the world (frame E with the body on, else the curve's
 * global frame) in the curve's stored coordinates. */
snake_vec2_t env_body_point(const snake_env_t *e, float x, float y);

/* The head's point and unit direction in stored coordinates: through the
 * estimate with the body on (after its first update), else the virtual head. */
void env_body_head(const snake_env_t *e, snake_vec2_t *h, snake_vec2_t *f);

/* SNAKE_OK with the body off; else fills *in from *m, dt and the tick's
 * contacts and returns snake_pose_check's status (SNAKE_E_NULL for m NULL). */
snake_status_t env_body_check(const snake_env_t *e, const snake_env_meas_t *m, float dt,
                              snake_pose_input_t *in);

/* The heading the directional controller acts on: the estimated travel
 * direction with heading_tau > 0 while fast enough, else theta_bar. */
float env_body_heading(const snake_env_t *e, float theta_bar);

/* Phase 6 of the tick with the body on: the pose update from *in (checked
 * by env_body_check in the same tick, not again: between the two only
 * phi_ref changes, within the joint limit, inside the pose's bounds even
 * where the caller passed it as meas->phi), the registration, the contacts
 * into the map, the jams. */
void env_body_tick(snake_env_t *e, const snake_pose_input_t *in, float theta_ref);

#endif /* SNAKE_ENV_INTERNAL_H */
