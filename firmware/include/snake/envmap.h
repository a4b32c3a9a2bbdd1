/* SPDX-License-Identifier: MIT
 * envmap.h - the environment-adaptive motion generator (paper Sec. V-E,
 * Fig. 10): a bounded obstacle map in the shape curve's coordinates, filled
 * from contact measurements (placed through the virtual snake's own pose)
 * and optionally from a prior map / forward range sensor, and the SCPs of
 * the lateral-undulation gait placed from it so that the curve bends around
 * obstacles on alternating sides at a clearance of r_link + r_obstacle - press,
 * and the body presses on them. Optional for the planar controller: its own
 * archive (libsnakeenv.a, firmware/src/env/), on top of libsnake.a.
 *
 * One section per job, each in its own source (firmware/src/env/):
 *   1. the obstacle map: merge, capacity, recentring       env_map.c
 *   2. range scans into the map, registration               env_scan.c
 *   3. SCP placement from the map                           env_place.c
 *   4. contacts: mapping, joint feedback, escape            env_react.c
 *   5. configuration, init and the tick                     envmap.c
 *   6. the real body: pose, registration, jams              env_body.c
 * snake_env_t holds one sub-struct of state per job (map, scan, place,
 * react, tick, body); the caller owns it and reads it, the functions below write it.
 *
 * Units m, rad, N, s; angles CCW from global x; links numbered 1 (tail) ..
 * N (head), joints 0 .. N - 2 in phi_ref (joint j between links j + 1 and
 * j + 2). Every function returns a snake_status_t (status.h) and is all or
 * nothing: a refused call changes neither *e nor its outputs. References
 * are the motion generator's (motion.h): clamped, never NaN. A state
 * corrupted behind the API (the map's or the scan's count beyond its
 * capacity, the gait entry due next beyond the gait) is refused with
 * SNAKE_E_RANGE by every call that reads them, before anything changes.
 */
#ifndef SNAKE_ENVMAP_H
#define SNAKE_ENVMAP_H

#include <stdint.h>
#include "snake/env_pose.h"
#include "snake/gait.h"
#include "snake/motion.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct snake_env snake_env_t;

/* --- 1. The obstacle map (env_map.c) ---
 *
 * SNAKE_ENV_MAP_CAPACITY entries, obst[0 .. n - 1], in the curve's stored
 * coordinates (global = c + origin). An observation within merge_dist of an
 * entry updates it: two seen ones (or two felt ones) are merged (mean of the
 * centres, the larger radius); a seen one replaces a felt one; a felt one
 * leaves a seen one as it is. When the map is full an entry behind the
 * newest SCP (along its frame) is dropped, the furthest behind first, else
 * the one furthest ahead; a new observation that would be first in that
 * order is not stored. Entries keep their index until they are dropped.
 * Whenever the curve is recentred (motion.h) every call below moves the map
 * (and the placement's target) with it, so their global positions stay. */
#ifndef SNAKE_ENV_MAP_CAPACITY
#define SNAKE_ENV_MAP_CAPACITY 32
#endif

typedef struct {
    snake_vec2_t c;       /* centre, curve stored coordinates (global = c + curve origin) */
    float r;              /* radius (m) */
    uint8_t from_contact; /* 1: placed from a contact (radius assumed) */
} snake_env_obst_t;

typedef struct {
    snake_env_obst_t obst[SNAKE_ENV_MAP_CAPACITY]; /* entries 0 .. n - 1 */
    uint16_t n;                                    /* 0 .. SNAKE_ENV_MAP_CAPACITY */
    snake_vec2_t origin;                           /* curve origin the entries are stored against */
    float dir_psi;    /* the last angle whose direction was taken (rad): a cache, */
    snake_vec2_t dir; /* (cos, sin) of dir_psi, reused while the newest SCP's psi is the same */
} snake_env_map_t;

/* An obstacle seen at global (x, y) with radius r (prior map / range
 * sensor; with the real body on, section 6, (x, y) is in the estimate's
 * frame E). SNAKE_E_NULL, SNAKE_E_NONFINITE, SNAKE_E_RANGE (r < 0 or > 10;
 * with the real body on also |x| or |y| > 1e6). */
snake_status_t snake_env_observe(snake_env_t *e, float x, float y, float r);

/* --- 2. Range scans (env_scan.c) ---
 *
 * A forward range sensor on the head. One scan: snake_env_scan_begin, then
 * snake_env_observe_rel for each obstacle seen at (fwd, lat) metres in the
 * head link's frame (forward along link N, lateral to its left) with radius
 * r, placed through the virtual snake's head (point N, angle theta_N, taken
 * once at the scan's first observation) - the robot does not know where it
 * is, only what it sees relative to itself - then snake_env_scan_end. An
 * observation outside a scan goes into the map at once.
 *
 * Scan end registers the virtual snake to the world (the robot slips, the
 * virtual snake does not): each observation is matched to the nearest seen
 * (not felt) map entry within SNAKE_ENV_MATCH_GATE; their mean offset d is
 * how far the virtual head is ahead of the real one. If any matched: while
 * at least support_min contacts were reported since the last tick,
 * lead += d . t (t the curve's unit tangent at the head), else lead = 0;
 * past lead_max the head's curve parameter moves back along the curve by
 * the excess (at most SNAKE_ENV_MAX_SHIFT per scan, never before s = 0), so
 * that the curve stays where it was placed among the obstacles and the
 * robot is on it where it really is; lead never falls below 0. Then the
 * observations, so corrected, replace their matched entries or are inserted
 * as for snake_env_observe. At most SNAKE_ENV_SCAN_CAPACITY observations
 * per scan (more are ignored). */
#define SNAKE_ENV_SCAN_CAPACITY 24
#define SNAKE_ENV_MATCH_GATE    0.15f
#define SNAKE_ENV_MAX_SHIFT     0.1f

typedef struct {
    snake_env_obst_t obs[SNAKE_ENV_SCAN_CAPACITY]; /* the scan in progress, 0 .. n - 1 */
    uint16_t n;                                    /* 0 .. SNAKE_ENV_SCAN_CAPACITY */
    uint8_t active;    /* 1 between snake_env_scan_begin and snake_env_scan_end */
    snake_vec2_t f;    /* the head's direction, taken at the scan's first observation */
    float lead;        /* estimated lead of the virtual head over the real one (m), >= 0 */
    float shift_total; /* metres the head was moved back, in all */
} snake_env_scan_t;

/* snake_env_scan_begin: SNAKE_E_NULL; drops a scan in progress.
 * snake_env_observe_rel: SNAKE_E_NULL, SNAKE_E_NONFINITE, SNAKE_E_RANGE
 * (r < 0 or > 10, |fwd| or |lat| > 100), SNAKE_E_EMPTY (no virtual snake
 * yet: before the first tick). snake_env_scan_end: SNAKE_E_NULL; SNAKE_OK
 * and nothing done without a scan begun. */
snake_status_t snake_env_scan_begin(snake_env_t *e);
snake_status_t snake_env_observe_rel(snake_env_t *e, float fwd, float lat, float r);
snake_status_t snake_env_scan_end(snake_env_t *e);

/* --- 3. SCP placement (env_place.c) ---
 *
 * How it steers approach 1 (snake_mg_*, motion.h): the generator it owns
 * appends the next SCP of its gait segment when the head reaches the curve's
 * end. Every tick, before snake_mg_step, the gait entry due next is
 * rewritten (the others are the base gait's): the lateral-undulation cycle
 * alternates a "crossing" SCP (entries 0, 2: curve angle +-60 deg) and an
 * "apex" SCP (entries 1, 3: curve angle 0). At a crossing the next obstacle
 * to wrap is chosen (below) and the crossing SCP placed from it; at the
 * following apex the apex SCP is placed, tangent along the SCP frame. With
 * no suitable obstacle the base gait's SCP is used (fall back to the gait
 * segment; its crossing is the one that keeps the sides alternating). The
 * frame angle psi is the directional controller's (18), computed as
 * snake_mg_step will (same theta_bar, theta_ref): the heading reference
 * still decides the way through.
 *
 * Choosing the obstacle, in the frame of the next SCP (forward f, left n) at
 * the last SCP L: for map entry c, r on side s (+1: on the left of the curve)
 * the crossing M and the apex P = L + 2 (M - L) are, at_flank = 1: M passes
 * the obstacle at the clearance r + r_link - press, normal to the crossing's
 * tangent; at_flank = 0: P = c - s (r + r_link - press) n beside it and M
 * half-way. Kept if the apex step (P - L) lies adv_min .. adv_max ahead
 * and lat_min .. lat_max across
 * in the crossing's direction, the crossing turns the other way from the
 * last one, and the path L -> M -> P keeps r_o + r_link - slack from every
 * other mapped obstacle (a gap the body cannot pass is not taken: counted in
 * refused_gaps). The nearest (smallest forward distance of M) wins, the
 * lower map index on a tie. The crossing's tangent is
 * twice the chord's slope, within +-80 deg (both Bezier segments regular).
 * A placed SCP the curve refuses as singular is dropped and the gait's
 * entry taken in the same tick (refused_plans). */
typedef struct {
    int8_t last_side;       /* lateral direction of the last crossing: +1 left, -1 right, 0 none */
    uint8_t have_target;    /* 1: the crossing of a plan went in, its apex is due */
    snake_vec2_t target;    /* apex to place next (stored coordinates) */
    int16_t target_obst;    /* its map entry, -1 none */
    uint8_t fb_k;           /* base crossing entry (0 or 2) used by the current fallback */
    uint32_t placed;        /* apexes placed from the map */
    uint32_t fallbacks;     /* apexes from the base gait */
    uint32_t refused_gaps;  /* candidates dropped for a blocked path (only those nearer
                             * than the best found so far have their path checked) */
    uint32_t refused_plans; /* planned SCPs the curve refused (singular): the gait's taken */
} snake_env_place_t;

/* The placement alone, for tests: the apex it would choose now from the
 * last SCP with frame angle psi (stored coordinates) into *apex and the map
 * entry into *obst. SNAKE_OK (found), SNAKE_E_NOT_FOUND (none: the gait
 * is used), SNAKE_E_NULL, SNAKE_E_NONFINITE (psi or the SCP). */
snake_status_t snake_env_choose(const snake_env_t *e, const snake_scp_t *last, float psi,
                                snake_vec2_t *apex, int16_t *obst);

/* --- 4. Contacts: mapping, feedback and escape (env_react.c) ---
 *
 * Contacts are reported between ticks, measured on the robot; the tick
 * (section 5) folds them in. A contact on link `link` at position s (m from
 * the link centre, + towards the head, |s| <= l / 2 + 0.1 %) with the obstacle on
 * side (+1 left, -1 right) is placed through the virtual snake of the last
 * tick at r_link + r_assumed from that point, as a felt map entry of radius
 * r_assumed, and counts towards the tick's support.
 *
 * Contact feedback (closed loop on the sensed forces, fb_gain != 0):
 * snake_env_contact_force also records the link's feedback for this tick,
 * c_i = side * min(1, force / fb_force) (0 for a link without contact). The
 * tick low-passes it, C_i += (c_i - C_i) dt / (fb_tau + dt), and after
 * snake_mg_step adds -fb_gain * C_i to the joints at link i's ends (phi_j =
 * theta_j - theta_{j+1}): for fb_gain > 0 the body curves around the
 * obstacle it touches (Liljebaeck et al. 2010: a link pushed on an obstacle
 * bends its neighbours towards it). Each joint's sum is clamped to the joint
 * limit; the virtual snake is not changed.
 *
 * Escape (escape_amp > 0): on isotropic ground a body with nothing to push
 * on cannot move by lateral undulation (it drifts backwards, the way its
 * wave travels), but a wave travelling from the tail to the head moves it
 * forwards. After search_ticks ticks without any contact, or from tick
 * search_ticks on while the summed contact force low-passed with escape_tau
 * stays below escape_force (> 0), the references cross-fade (weight w at
 * dt / escape_blend a tick) to the serpenoid (gait.h) with escape_amp,
 * escape_omega, escape_delta < 0 and the heading offset -escape_k (theta_ref
 * - theta_bar) (clamped to +-escape_max_off); otherwise they fade back. The
 * curve and the virtual snake run on underneath, so the map stays in their
 * frame. References: phi = (1 - w) phi_curve + w phi_serpenoid, clamped to
 * the joint limit. Search (search_gain > 1, same quiet time): the fallback
 * gait's steps are scaled by search_gain and the map is not used. */
typedef struct {
    float fb[SNAKE_MAX_LINKS];         /* feedback of the tick: side * min(1, F / fb_force),
                                        * per link (index link - 1) */
    float fb_lp[SNAKE_MAX_LINKS];      /* ... low-passed (fb_tau): what is applied */
    snake_serpenoid_t escape;          /* the escape gait */
    float escape_w;                    /* its weight in the references, 0 .. 1 */
    float escape_t;                    /* its time (s), kept within one period */
    float escape_ref[SNAKE_MAX_LINKS]; /* its references of the tick (rad) */
} snake_env_react_t;

/* SNAKE_E_NULL, SNAKE_E_NONFINITE, SNAKE_E_RANGE (link outside 1 .. N, side
 * not +-1, s out of range), SNAKE_E_EMPTY (no virtual snake yet, or a link of
 * no length). */
snake_status_t snake_env_contact(snake_env_t *e, uint16_t link, float s, float side);

/* snake_env_contact with the measured normal force (N, >= 0), summed into
 * the tick's force (saturating at FLT_MAX). Same statuses, and
 * SNAKE_E_NONFINITE / SNAKE_E_RANGE for a force that is not finite or < 0. */
snake_status_t snake_env_contact_force(snake_env_t *e, uint16_t link, float s, float side,
                                       float force);

/* --- 5. Configuration, init and the tick (envmap.c) --- */
typedef struct {
    float r_link;           /* capsule radius of the links (m), [0, 1] */
    float r_assumed;        /* obstacle radius assumed for a contact (m), [0, 1] */
    float press;            /* how far inside the clearance the apex sits (m), [0, 0.1] */
    float adv_min, adv_max; /* forward window for the next obstacle (m), 0 < min < max <= 1000 */
    float lat_min, lat_max; /* apex lateral step window (m), 0 <= min < max <= 1000 */
    float merge_dist;       /* observations closer than this are one obstacle (m), > 0 */
    float lead_max;         /* registration: lead of the virtual head allowed before the
                             * head is moved back (m), [0, 1e6]; 1e6 = off */
    uint8_t at_flank;       /* 1 (default): obstacles at the crossings (flanks), 0: at the apexes */
    float slack;            /* the path may pass other obstacles this much inside r + r_link (m),
                             * [0, 0.1] */
    uint16_t support_min;   /* registration runs only while at least this many links
                             * report a contact (see snake_env_scan_end) */
    float behind;           /* obstacles up to this far behind the last SCP count too (m),
                             * [0, 100]: their lateral place sets an apex adv_min ahead */
    float fb_gain;          /* contact feedback (snake_env_contact_force): rad added to the two
                             * joints of a touching link at force fb_force, [-1, 1]; > 0 bends
                             * them towards the obstacle (wraps it), < 0 away; 0 = off */
    float fb_force;         /* force at which the feedback saturates (N), (0, 1e4] */
    float fb_tau;          /* time constant of the feedback's low-pass (s), [0, 10]: 0 = one tick */
    uint32_t search_ticks; /* search: after this many ticks without any contact ... */
    float search_gain;     /* ... the fallback gait's lateral steps are scaled by this, [1, 4]
                            * (1 = off), until a contact is felt again */
    float escape_amp;      /* escape (section 4): amplitude of the head-ward serpenoid
                            * run after search_ticks without contact (rad), [0, pi/2]; 0 = off */
    float escape_omega;    /* its angular frequency (rad/s), (0, 20] */
    float escape_delta;    /* its phase shift between joints (rad), [-pi, 0): negative, so the
                            * wave travels from the tail to the head */
    float escape_k;        /* its heading gain: offset = -escape_k * (theta_ref - theta_bar)
                            * (rad/rad), [0, 10], clamped to +-escape_max_off */
    float escape_max_off;  /* (rad), [0, pi/2] */
    float escape_blend;    /* time to cross-fade into / out of it (s), (0, 10] */
    float escape_force;    /* ... also while the sensed contact force, summed over the links and
                            * low-passed with escape_tau, stays below this (N), [0, 1e4]; 0 = off */
    float escape_tau;      /* (s), (0, 100] */
} snake_env_config_t;

/* What the tick counts: the contacts reported since the last tick, folded
 * in by it (all saturating). */
typedef struct {
    uint16_t support;      /* contacts reported since the last tick */
    uint16_t support_last; /* ... in the tick before */
    uint32_t quiet_ticks;  /* ticks since the last contact */
    float force_tick;      /* contact force reported since the last tick (N) */
    float force_lp;        /* ... low-passed (escape_tau) */
    uint32_t ticks;        /* ticks taken */
} snake_env_tick_t;

/* --- 6. The real body (env_body.c; docs/obstacles.md section 3) ---
 *
 * Off until snake_env_body_init; then every tick estimates the real body's
 * pose (snake_pose_update, env_pose.h) from the tick's measurements (joint
 * feedback, IMU) and the contacts reported since the last tick, and:
 *
 * Registration. The map is a map of the real world: an entry is fixed in
 * the estimate's world frame E. The curve and the virtual snake live in
 * their own frame V (curve global), which the real body slips away from.
 * Each tick the rigid transform T(q) = R q + t from E to V that lays the
 * estimated link centres q_i best onto the virtual snake's v_i (least
 * squares, Procrustes: R's angle atan2(S_x, S_d) with S_d = sum (q_i - q)
 * . (v_i - v), S_x = sum (q_i - q) x (v_i - v), q, v the means; t = v - R q),
 * low-passed with tau (first order on cos, sin and t, then normalised), is
 * the offset between the two; the map (and a scan in progress; not the
 * apex target of a crossing already in the curve) is kept in V through the
 * current T: when T changes to T',
 * every entry c moves to T' T^-1 c. So the placement (section 3), unchanged,
 * bends the curve where the body, which follows the curve displaced by T^-1,
 * meets the pegs. Contacts are placed through the estimated link (its centre
 * and angle) at r_link + r_assumed, range readings through the estimated
 * head (link N's end and angle), an observation at global (x, y) is in E;
 * all go into the map through T.
 *
 * Jams (jam_window > 0). A jam is jam_window seconds in which the estimated
 * centre of mass stays within jam_dist of where it was while the summed
 * contact force low-passed with escape_tau is at least jam_force (section
 * 5's force_lp). On a jam (and again after every further jam_window without
 * progress, counted in retries): the placement's side is flipped at the
 * next crossing (which then bends the other way; an apex due keeps its
 * crossing's plan), the head is moved
 * back along the curve by jam_back metres (at most to s = 0), spread over
 * the ticks at jam_rate m/s (jam_rate dt a tick; jam_rate 0: all in the
 * tick of the jam), and for jam_hold seconds the escape gait (section 4;
 * escape_amp > 0) is faded in.
 * The jam is resolved when the estimate has moved jam_dist from its place;
 * its resolution time (from its detection) is summed.
 *
 * Progress (go_speed > 0). The estimate's centre-of-mass velocity along
 * theta_ref, low-passed, G += (V . u(theta_ref) - G) dt / (go_tau + dt).
 * While G >= go_speed the escape (section 4) is not faded in (a jam's hold
 * included); while also the contacts are weak (section 5's force_lp below
 * escape_force > 0: the ground, not the pegs, propels: anisotropic
 * friction) the crossings are the gait's own, the map not used (section
 * 3's fallback).
 *
 * Heading (heading_tau > 0). The directional controller (the placement's
 * frame and snake_mg_step's (18), the escape's offset) acts on the estimated
 * travel direction instead of the theta_bar given: the estimate's centre of
 * mass velocity low-passed, W += (V - W) dt / (heading_tau + dt), and
 * atan2(W_y, W_x) (frame E, the IMU's: the frame of theta_ref), while
 * |W| >= heading_speed (else theta_bar as given). */
typedef struct {
    snake_pose_config_t pose; /* the estimator (env_pose.h); n_links, 2 half_length = the mg's */
    float tau;                /* low-pass of the registration (s), [0, 100]; 0 = each tick's T */
    float jam_window;         /* s, [0, 1e4]; 0 = no jam detection */
    float jam_dist;           /* m, (0, 100] */
    float jam_force;          /* N, [0, 1e5] */
    float jam_back;           /* m, [0, 10] */
    float jam_hold;           /* s, [0, 1e4] */
    float jam_rate;           /* m/s, [0, 100]: the back-off's speed; 0 = all in one tick */
    float go_speed;           /* m/s, [0, 10]: no escape while the estimate advances this fast */
    float go_tau;             /* s, (0, 100]: the low-pass of that advance */
    float heading_tau;        /* s, [0, 100]: > 0 the heading below; 0 = theta_bar as given */
    float heading_speed;      /* m/s, [0, 10] */
} snake_env_body_config_t;

/* One tick's measurements: the n_joints joint angles phi (rad) and speeds
 * dphi (rad/s) from the joint feedback, the head link's yaw (any branch)
 * and yaw rate (rad, rad/s) from the IMU. */
typedef struct {
    const float *phi, *dphi;
    uint16_t n_joints;
    float yaw, yaw_rate;
} snake_env_meas_t;

typedef struct {
    uint8_t on; /* 1 after snake_env_body_init */
    snake_env_body_config_t cfg;
    snake_pose_t pose;                                /* the estimate (frame E) */
    snake_pose_contact_t ct[SNAKE_POSE_MAX_CONTACTS]; /* contacts since the last tick */
    uint16_t n_ct;                                    /* 0 .. SNAKE_POSE_MAX_CONTACTS */
    float rc, rs;                                     /* T's rotation: cos, sin */
    snake_vec2_t t;                                   /* T's translation (m) */
    uint32_t pose_refused;                            /* updates the estimator refused */
    snake_vec2_t anchor;                              /* jams: where progress was last seen */
    float still;                                      /* s without progress */
    float jam_age;                                    /* s since the jam was detected */
    float hold;                                       /* s of escape left */
    float back;                                       /* m of the back-off still to move */
    float go;                         /* advance along theta_ref, low-passed (m/s) */
    uint8_t jammed;                   /* 1 while a jam is unresolved */
    uint8_t flip;                     /* 1: flip the side at the next crossing */
    uint32_t jams, retries, resolved; /* jams detected, re-tries, resolved */
    float resolve_s;                  /* their resolution times, summed (s) */
    snake_vec2_t w;                   /* the low-passed velocity (m/s, E) */
} snake_env_body_t;

/* Defaults for n links of length link_length: the pose's
 * (snake_pose_config_default), tau 0, jam_window 0 (off), jam_dist 0.05,
 * jam_force 5, jam_back 0.1, jam_hold 2, jam_rate 0.6, go_speed 0 (off), go_tau 1,
 * heading_tau 0 (off), heading_speed 0.02. SNAKE_E_NULL,
 * SNAKE_E_NONFINITE, SNAKE_E_RANGE (as snake_pose_config_default). */
snake_status_t snake_env_body_config_default(snake_env_body_config_t *c, uint16_t n_links,
                                             float link_length);

/* Switches the real body on, the estimate at rest with its centre of mass
 * at (px, py) in E, T the identity, every counter 0. SNAKE_E_NULL;
 * SNAKE_E_NONFINITE; SNAKE_E_RANGE (a field out of range, the pose's
 * n_links or link length not the generator's, a corrupted state), or
 * snake_pose_init's status. Refused: *e unchanged. */
snake_status_t snake_env_body_init(snake_env_t *e, const snake_env_body_config_t *c, float px,
                                   float py);

struct snake_env {
    snake_mg_t mg;     /* the lateral-undulation generator it steers */
    snake_gait_t base; /* its gait segment, as given */
    snake_env_config_t cfg;
    snake_env_map_t map;     /* section 1 */
    snake_env_scan_t scan;   /* section 2 */
    snake_env_place_t place; /* section 3 */
    snake_env_react_t react; /* section 4 */
    snake_env_tick_t tick;   /* section 5 */
    snake_env_body_t body;   /* section 6 */
};

/* Defaults for links of link_length (m): r_link 0.03, r_assumed 0.05,
 * press 0.01, adv_min 1.5, adv_max 5, lat_min 0.5, lat_max 4 link lengths,
 * merge_dist 0.05, at_flank 1, support_min 2, lead_max 1e6 (off), fb_gain 0
 * (off), fb_force 20, search_ticks 1000, search_gain 1 (off), escape_amp 0
 * (off) with omega 70 deg/s, delta -40 deg, k 0.5, max_off 30 deg, blend
 * 0.5 s, tau 3 s. SNAKE_E_NULL; SNAKE_E_NONFINITE; SNAKE_E_RANGE
 * (link_length <= 0 or > 100). */
snake_status_t snake_env_config_default(snake_env_config_t *cfg, float link_length);

/* Sets the generator up with a lateral-undulation style gait (4 entries,
 * crossing/apex alternating: snake_gait_lateral_undulation), an empty map
 * and every counter 0. SNAKE_E_NULL, SNAKE_E_NONFINITE, SNAKE_E_RANGE (a
 * field outside its range above, a window out of order, gait->n != 4), or
 * snake_serpenoid_init's / snake_mg_init's status. */
snake_status_t snake_env_init(snake_env_t *e, const snake_mg_config_t *mg_cfg,
                              const snake_gait_t *gait, const snake_env_config_t *cfg);

/* One control tick: fold the contacts in (tick), place the next SCP from
 * the map or fall back (section 3), snake_mg_step (motion.h; same
 * arguments and statuses), then the contact feedback and the escape on its
 * references (section 4), then with the real body on (section 6) the pose
 * update from *meas and the contacts, the registration and the jams. meas
 * may be NULL while the body is off (it is not read then). All or nothing
 * as snake_mg_step: every argument (*meas included, as snake_pose_update
 * checks it) is checked before anything changes, and a tick snake_mg_step
 * refuses leaves *e (the contacts, counters, plan and pose included) and
 * phi_ref as they were. A pose update refused after a taken step (a result
 * not finite: cannot happen within the checked bounds) keeps the last
 * estimate and counts in body.pose_refused. SNAKE_E_NULL (also meas NULL
 * with the body on); SNAKE_E_NONFINITE (dt, theta_ref - theta_bar, a
 * measurement); SNAKE_E_RANGE (dt <= 0, n_joints != N - 1, a measurement
 * outside snake_pose_update's bounds, dt > 1 s with the body on), or
 * snake_mg_step's status. */
snake_status_t snake_env_step(snake_env_t *e, float dt, float theta_bar, float theta_ref,
                              const snake_env_meas_t *meas, float *phi_ref, uint16_t n_joints);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_ENVMAP_H */
