/* SPDX-License-Identifier: MIT
 * world.h - obstacles for model (1): circular pegs and straight walls, links
 * as capsules, a unilateral penalty contact (Hunt-Crossley) at the closest
 * point with optional Coulomb friction at the obstacle, the contact force
 * applied AT THE CONTACT POINT (so it gives the link a moment about its
 * centre), and a uniform-grid broad phase. Derivation: docs/obstacles.md.
 *
 * Conventions of model.h (SI units, link k = 0..N-1 in arrays, link 1 the
 * tail). A link is the segment of length 2l between C - l t and C + l t,
 * C its centre, t = (cos theta, sin theta) pointing to the HEAD end, swept
 * by a disc of radius r_link (a capsule).
 *
 * Contact law, per contact pair (obstacle point q of radius R, closest point
 * P on the link axis, d = |P - q|, normal n = (P - q)/d from obstacle to link):
 *   penetration   delta    = r_link + R - d             (contact iff > 0)
 *   its rate      ddelta   = -(v_c . n),  v_c the velocity of the link's
 *                            surface point Pc = P - r_link n (obstacles are static)
 *   normal force  F_n      = max(0, k delta (1 + c ddelta))   (Hunt-Crossley with a
 *                            linear spring: damped, NEVER pulling)
 *   friction      F_t      = -mu F_n v_t / sqrt(|v_t|^2 + eps^2),  v_t = v_c - (v_c . n) n
 *   on the link   F = F_n n + F_t at Pc: F adds to the link's f_x, f_y exactly as
 *                 ground friction does, and tau = (Pc - C) x F to the right-hand
 *                 side of the theta equation (model-notes section 6):
 *                 M theta'' + W theta'^2 - l S K f_x + l C K f_y = D^T u + tau.
 * Pairs: a peg is one pair (its centre against the link axis). A wall
 * (segment a-b, half thickness R) gives up to four: each link end against
 * the wall segment, and each wall end against the link axis when it
 * projects strictly inside the link (so that a link lying along a wall is
 * held at both ends and a wall's end is felt by the link's side). A wall
 * of zero length (a = b) is a peg of radius R at a: one pair, the same
 * force to the bit.
 *
 * Bounds: every peg centre and wall end within |x|, |y| <=
 * SNAKE_WORLD_MAX_COORD (so a wall is at most 2 sqrt(2) 10^4 m long and its
 * squared length finite), every radius and half thickness in [0,
 * SNAKE_WORLD_MAX_RADIUS]; snake_world_init refuses anything else.
 *
 * Broad phase: pegs are binned by their centre into a uniform grid (cell
 * size `cell`, compressed rows in caller-owned arrays: no heap); a link
 * looks only at the cells its bounding box, grown by r_link + the largest
 * peg radius, overlaps. Walls are few (a corridor has two) and are tested
 * against every link. A robot whose bounding circle misses the whole field
 * costs one test.
 *
 * Statuses as in model.h; on failure outputs are unchanged.
 */
#ifndef SNAKE_SIM_WORLD_H
#define SNAKE_SIM_WORLD_H

#include "model.h"

#ifdef __cplusplus
extern "C" {
#endif

/* Documented defaults (docs/obstacles.md; the step study there). */
#define SNAKE_WORLD_DEFAULT_R_LINK 0.03  /* capsule radius (m) */
#define SNAKE_WORLD_DEFAULT_K      2.0e6 /* contact stiffness (N/m) */
#define SNAKE_WORLD_DEFAULT_C      5.0   /* Hunt-Crossley damping (s/m) */
#define SNAKE_WORLD_DEFAULT_MU     0.0   /* obstacle Coulomb friction */
#define SNAKE_WORLD_DEFAULT_EPS    1e-3  /* its sgn regularisation (m/s) */
#define SNAKE_WORLD_MAX_WALLS      64
#define SNAKE_WORLD_MAX_COORD      1.0e4 /* |x|, |y| of a peg centre or wall end (m) */
#define SNAKE_WORLD_MAX_RADIUS     10.0  /* a peg's radius, a wall's half thickness (m) */

typedef struct {
    double x, y, r; /* centre (m), radius (m) >= 0 */
} snake_peg_t;

typedef struct {
    double x0, y0, x1, y1; /* end points (m) */
    double r;              /* half thickness (m) >= 0 */
} snake_wall_t;

typedef struct {
    double r_link; /* capsule radius (m), >= 0 */
    double k;      /* stiffness (N/m), > 0 */
    double c;      /* Hunt-Crossley damping (s/m), >= 0 */
    double mu;     /* Coulomb coefficient at the obstacle, >= 0 */
    double eps;    /* its regularisation (m/s), > 0 */
} snake_contact_params_t;

typedef struct {
    snake_contact_params_t cp;
    const snake_peg_t *pegs;
    int n_pegs;
    const snake_wall_t *walls;
    int n_walls;
    /* grid over the pegs' centres */
    double cell, gx0, gy0, rmax;
    double bx0, by0, bx1, by1; /* bounding box of every obstacle, grown by its radius */
    int nx, ny;
    const int *cell_start; /* nx*ny + 1 entries */
    const int *items;      /* n_pegs peg indices, by cell */
} snake_world_t;

/* Per-link contact summary (what a sensor on the link would report). */
typedef struct {
    int n;        /* contact pairs touching this link */
    double f;     /* sum of the normal forces F_n (N) */
    double side;  /* of the largest: +1 obstacle on the link's left, -1 right, 0 none */
    double s;     /* of the largest: position along the link from its centre (m),
                   * in [-l, l], + towards the head end */
    double depth; /* largest penetration delta (m), 0 if none */
} snake_link_contact_t;

/* Defaults above. SNAKE_E_NULL. */
snake_status_t snake_contact_params_default(snake_contact_params_t *cp);

/* The number of int entries cell_start needs for these pegs and this cell
 * size (nx*ny + 1), or -1 for bad input (NULL pegs with n > 0, n < 0,
 * cell <= 0 or not finite, a non-finite peg). */
long snake_world_cells_needed(const snake_peg_t *pegs, int n_pegs, double cell);

/* Builds the world: checks every obstacle (finite, within the bounds above,
 * walls at most SNAKE_WORLD_MAX_WALLS), the contact parameters, and fills the grid into
 * cell_start[cell_cap] and items[n_pegs] (caller-owned, kept by reference
 * with pegs and walls: they must outlive the world). cell > 0 (m); about
 * 2l + 2 r_link is a good value. SNAKE_E_NULL, SNAKE_E_NONFINITE,
 * SNAKE_E_RANGE (bad value, cell_cap < snake_world_cells_needed). */
snake_status_t snake_world_init(snake_world_t *w, const snake_contact_params_t *cp,
                                const snake_peg_t *pegs, int n_pegs, const snake_wall_t *walls,
                                int n_walls, double cell, int *cell_start, long cell_cap,
                                int *items);

/* dx = f(t, x, u) of model (1) with the world's contact forces; w NULL is
 * snake_model_rhs. Errors as snake_model_rhs. */
snake_status_t snake_model_rhs_world(const snake_model_params_t *p, const snake_world_t *w,
                                     double t, const double *x, const double *u, double *dx);

/* The contact forces alone: per link fx[N], fy[N] (at the centre, global)
 * and tau[N] (moment about the centre), as the right-hand side uses them. */
snake_status_t snake_model_contact_forces(const snake_model_params_t *p, const snake_world_t *w,
                                          const double *x, double *fx, double *fy, double *tau);

/* The per-link summary (out[N]) and, if energy is not NULL, the stored
 * elastic energy sum k delta^2 / 2 (J) and, if max_depth is not NULL, the
 * largest penetration over all pairs (m). */
snake_status_t snake_model_contacts(const snake_model_params_t *p, const snake_world_t *w,
                                    const double *x, snake_link_contact_t *out, double *energy,
                                    double *max_depth);

/* sizeof(snake_world_t), for callers that hold it as opaque bytes (ctypes). */
unsigned long snake_world_sizeof(void);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_SIM_WORLD_H */
