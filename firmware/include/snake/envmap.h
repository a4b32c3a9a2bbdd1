/*
 * envmap.h - the environment-adaptive motion generator (paper Sec. V-E,
 * Fig. 10): a bounded obstacle map in the shape curve's coordinates, filled
 * from contact measurements (placed through the virtual snake's own pose)
 * and optionally from a prior map / forward range sensor, and the SCPs of
 * the lateral-undulation gait placed from it so that the curve bends around
 * obstacles on alternating sides at a clearance of r_link + r_obstacle - press,
 * and the body presses on them. Optional for the planar controller: its own
 * archive (libsnakeenv.a, firmware/src/env/), on top of libsnake.a.
 *
 * How it steers approach 1 (snake_mg_*, motion.h): the generator it owns
 * appends the next SCP of its gait segment when the head reaches the curve's
 * end. Every tick, before snake_mg_step, this module rewrites the gait entry
 * due next (and restores the others from the base gait): the lateral-
 * undulation cycle alternates a "crossing" SCP (entries 0, 2: curve angle
 * +-60 deg) and an "apex" SCP (entries 1, 3: curve angle 0). At a crossing
 * it picks the next obstacle to wrap (below) and places the crossing SCP
 * half-way to it with a tangent twice as steep as the chord (so both Bezier
 * segments are regular); at the following apex it places the apex SCP beside
 * the obstacle, tangent along the SCP frame. With no suitable obstacle the
 * base gait's SCP is used (fall back to the gait segment; its crossing is
 * the one that keeps the sides alternating). The
 * frame angle psi is the directional controller's (18), computed exactly as
 * snake_mg_step will (same theta_bar, theta_ref): the heading reference still
 * decides the way through.
 *
 * Choosing the obstacle, in the frame of the next SCP (forward f, left n) at
 * the last SCP L: obstacles whose centre lies a in [adv_min, adv_max] ahead,
 * wrapped on the side opposite to the previous one (an apex on the left of
 * the curve has its obstacle on the right, and the next one on the left);
 * the apex P = c - side (r + r_link - press) n must lie h = (P - L) . n with
 * -side h in [lat_min, lat_max]; and the path L -> P (the chord through the
 * crossing point) must keep r_o + r_link from every other mapped obstacle
 * (a gap the body cannot pass is not taken). The nearest (smallest a) wins.
 *
 * Contact feedback (closed loop on the sensed forces, optional): after
 * snake_mg_step the joint references next to each touching link are bent
 * by fb_gain (snake_env_contact_force); the virtual snake is not changed.
 *
 * Map: SNAKE_ENV_MAP_CAPACITY entries (centre in the curve's stored
 * coordinates, radius). An observation within merge_dist of an entry
 * updates it (mean of the centres, larger radius); when the map is full an
 * entry behind the newest SCP (along its frame) is dropped, the furthest
 * behind first, else the one furthest ahead (a new observation that would
 * be first in that order is not stored).
 * When the curve is recentred (motion.h) the map is moved with it.
 *
 * Units m, rad, N; angles CCW from global x. All or nothing: a refused call
 * changes nothing; references are the motion generator's (clamped, never
 * NaN).
 */
#ifndef SNAKE_ENVMAP_H
#define SNAKE_ENVMAP_H

#include <stdint.h>
#include "snake/gait.h"
#include "snake/motion.h"

#ifdef __cplusplus
extern "C" {
#endif

#ifndef SNAKE_ENV_MAP_CAPACITY
#define SNAKE_ENV_MAP_CAPACITY 32
#endif
#define SNAKE_ENV_SCAN_CAPACITY_ 24

typedef struct {
    snake_vec2_t c;       /* centre, curve stored coordinates (global = c + curve origin) */
    float r;              /* radius (m) */
    uint8_t from_contact; /* 1: placed from a contact (radius assumed) */
} snake_env_obst_t;

typedef struct {
    float r_link;           /* capsule radius of the links (m), [0, 1] */
    float r_assumed;        /* obstacle radius assumed for a contact (m), [0, 1] */
    float press;            /* how far inside the clearance the apex sits (m), [0, 0.1] */
    float adv_min, adv_max; /* forward window for the next obstacle (m), 0 < min < max */
    float lat_min, lat_max; /* apex lateral step window (m), 0 <= min < max */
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
    float escape_amp;      /* escape (see snake_env_step): amplitude of the head-ward serpenoid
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

typedef struct {
    snake_mg_t mg;     /* the lateral-undulation generator it steers */
    snake_gait_t base; /* its gait segment, as given */
    snake_env_config_t cfg;
    snake_env_obst_t map[SNAKE_ENV_MAP_CAPACITY];
    uint16_t n_map;
    snake_vec2_t origin; /* curve origin the map is stored against */
    int8_t last_side;    /* lateral direction of the last crossing: +1 left, -1 right */
    uint8_t have_target;
    snake_vec2_t target;    /* apex to place next (stored coordinates) */
    int16_t target_obst;    /* its map entry */
    uint8_t fb_k;           /* base crossing entry used by the current fallback */
    uint32_t placed;        /* apexes placed from the map */
    uint32_t fallbacks;     /* apexes from the base gait */
    uint32_t refused_gaps;  /* candidates dropped for a blocked path */
    uint32_t refused_plans; /* planned SCPs the curve refused (singular): the gait's taken */
    snake_env_obst_t scan[SNAKE_ENV_SCAN_CAPACITY_]; /* the scan in progress */
    uint16_t n_scan;
    uint8_t scanning;
    snake_vec2_t scan_f;       /* the head's direction, taken at the scan's first observation */
    float shift_total;         /* registration: metres the head was moved back */
    float lead;                /* estimated lead of the virtual head over the real one (m) */
    uint16_t support;          /* contacts reported since the last step */
    uint16_t support_last;     /* ... in the tick before */
    uint32_t quiet_ticks;      /* ticks since the last contact (saturating) */
    float fb[SNAKE_MAX_LINKS]; /* contact feedback of the tick: side * min(1, F / fb_force) per link
                                */
    float fb_lp[SNAKE_MAX_LINKS];      /* ... low-passed (fb_tau): what is applied */
    snake_serpenoid_t escape;          /* the escape gait */
    float escape_w;                    /* its weight in the references, 0 .. 1 */
    float escape_t;                    /* its time (s), kept within one period */
    float escape_ref[SNAKE_MAX_LINKS]; /* its references of the tick (rad) */
    float force_tick;                  /* contact force sensed since the last step (N) */
    float force_lp;                    /* ... low-passed (escape_tau) */
    uint32_t ticks;                    /* steps taken (saturating) */
} snake_env_t;

/* Defaults for links of link_length (m): r_link 0.03, r_assumed 0.05,
 * press 0.01, adv_min 1.5, adv_max 5, lat_min 0.5, lat_max 4 link lengths,
 * merge_dist 0.05. SNAKE_E_NULL; SNAKE_E_NONFINITE; SNAKE_E_RANGE
 * (link_length <= 0). */
snake_status_t snake_env_config_default(snake_env_config_t *cfg, float link_length);

/* Sets the generator up with a lateral-undulation style gait (4 entries,
 * crossing/apex alternating: snake_gait_lateral_undulation). SNAKE_E_NULL,
 * SNAKE_E_NONFINITE, SNAKE_E_RANGE (a window out of order, gait->n != 4),
 * or snake_mg_init's status. */
snake_status_t snake_env_init(snake_env_t *e, const snake_mg_config_t *mg_cfg,
                              const snake_gait_t *gait, const snake_env_config_t *cfg);

/* An obstacle seen at global (x, y) with radius r (prior map / range
 * sensor). SNAKE_E_NULL, SNAKE_E_NONFINITE, SNAKE_E_RANGE (r < 0 or > 10). */
snake_status_t snake_env_observe(snake_env_t *e, float x, float y, float r);

/* A forward range sensor on the head. One scan: snake_env_scan_begin, then
 * snake_env_observe_rel for each obstacle seen at (fwd, lat) metres in the
 * head link's frame (forward along link N, lateral to its left) with radius
 * r, placed through the virtual snake's head (point N, angle theta_N) - the
 * robot does not know where it is, only what it sees relative to itself -
 * then snake_env_scan_end. Scan end registers the virtual snake to the
 * world (the robot slips, the virtual snake does not): each observation is
 * matched to the nearest mapped one within SNAKE_ENV_MATCH_GATE; their mean
 * offset d is how far the virtual head is ahead of the real one, and the
 * head's curve parameter moves back along the curve by d . t (t the curve's
 * tangent at the head; at most SNAKE_ENV_MAX_SHIFT per scan, never before
 * s = 0), so that the curve stays where it was placed among the obstacles
 * and the robot is on it where it really is. Then the observations, so
 * corrected, are merged into the map. At most SNAKE_ENV_SCAN_CAPACITY
 * observations per scan (more are ignored). SNAKE_E_NULL, SNAKE_E_NONFINITE,
 * SNAKE_E_RANGE (r < 0 or > 10, |fwd| or |lat| > 100), SNAKE_E_EMPTY (no
 * virtual snake yet). */
#define SNAKE_ENV_SCAN_CAPACITY SNAKE_ENV_SCAN_CAPACITY_
#define SNAKE_ENV_MATCH_GATE    0.15f
#define SNAKE_ENV_MAX_SHIFT     0.1f
snake_status_t snake_env_scan_begin(snake_env_t *e);
snake_status_t snake_env_observe_rel(snake_env_t *e, float fwd, float lat, float r);
snake_status_t snake_env_scan_end(snake_env_t *e);

/* A contact measured on link `link` (1 = tail .. N = head) at position s
 * (m from the link centre, + towards the head, |s| <= l) with the obstacle
 * on side (+1 left, -1 right): the obstacle is placed through the virtual
 * snake of the last tick at r_link + r_assumed from that point. SNAKE_E_NULL,
 * SNAKE_E_NONFINITE, SNAKE_E_RANGE (link, side or s out of range),
 * SNAKE_E_EMPTY (no virtual snake yet). */
snake_status_t snake_env_contact(snake_env_t *e, uint16_t link, float s, float side);

/* snake_env_contact with the measured normal force (N, >= 0): besides
 * placing the obstacle, the link's feedback for this tick is recorded,
 * c_i = side * min(1, force / fb_force) (0 for a link without contact).
 * snake_env_step low-passes it, C_i += (c_i - C_i) dt / (fb_tau + dt), and
 * adds -fb_gain * C_i to joints i-1 and i (the joints at link i's ends, where
 * phi_j = theta_j - theta_{j+1}): for fb_gain > 0 the body curves around
 * the obstacle it touches (Liljebaeck et al. 2010: a link pushed on an
 * obstacle bends its neighbours towards it). Each joint's sum is clamped
 * to the joint limit. Same statuses as snake_env_contact, and
 * SNAKE_E_NONFINITE / SNAKE_E_RANGE for a force that is not finite or < 0. */
snake_status_t snake_env_contact_force(snake_env_t *e, uint16_t link, float s, float side,
                                       float force);

/* One control tick: place the next SCP from the map (or fall back), then
 * snake_mg_step (motion.h; same arguments, statuses, and all-or-nothing
 * behaviour: on failure the gait entries are restored and the references
 * kept). A placed SCP that the curve refuses as singular is dropped and the
 * gait's entry taken in the same tick (refused_plans counts them).
 *
 * Escape (escape_amp > 0): on isotropic ground a body with nothing to push
 * on cannot move by lateral undulation (it drifts backwards, the way its
 * wave travels), but a wave travelling from the tail to the head moves it
 * forwards. After search_ticks ticks without any contact the references
 * cross-fade (over escape_blend) to the serpenoid (gait.h) with escape_amp,
 * escape_omega, escape_delta < 0 and the heading offset -escape_k (theta_ref
 * - theta_bar) (clamped); at the next contact they fade back. The curve and
 * the virtual snake run on underneath, so the map stays in their frame.
 * References: phi = (1 - w) phi_curve + w phi_serpenoid, clamped to the
 * joint limit. */
snake_status_t snake_env_step(snake_env_t *e, float dt, float theta_bar, float theta_ref,
                              float *phi_ref, uint16_t n_joints);

/* The placement alone, for tests: the apex it would choose now from the
 * last SCP with frame angle psi (stored coordinates) into *apex and the map
 * entry into *obst. SNAKE_OK (found), SNAKE_E_NOT_FOUND (none: the gait
 * is used), SNAKE_E_NULL, SNAKE_E_NONFINITE. */
snake_status_t snake_env_choose(const snake_env_t *e, const snake_scp_t *last, float psi,
                                snake_vec2_t *apex, int16_t *obst);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_ENVMAP_H */
