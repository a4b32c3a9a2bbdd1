/* SPDX-License-Identifier: MIT
 * model_contact.c - obstacles (world.h): the world and its grid, the contact
 * law at the closest point, and the right-hand side with contact forces.
 * No heap: the grid lives in caller-owned arrays, work arrays on the stack.
 */
#include "model_internal.h"

#include <math.h>
#include <stddef.h>

#define MAXN SNAKE_MODEL__MAXN

snake_status_t snake_contact_params_default(snake_contact_params_t *cp)
{
    if (cp == NULL) {
        return SNAKE_E_NULL;
    }
    cp->r_link = SNAKE_WORLD_DEFAULT_R_LINK;
    cp->k = SNAKE_WORLD_DEFAULT_K;
    cp->c = SNAKE_WORLD_DEFAULT_C;
    cp->mu = SNAKE_WORLD_DEFAULT_MU;
    cp->eps = SNAKE_WORLD_DEFAULT_EPS;
    return SNAKE_OK;
}

unsigned long snake_world_sizeof(void)
{
    return (unsigned long)sizeof(snake_world_t);
}

static snake_status_t check_cp(const snake_contact_params_t *cp)
{
    if (!isfinite(cp->r_link) || !isfinite(cp->k) || !isfinite(cp->c) || !isfinite(cp->mu) ||
        !isfinite(cp->eps)) {
        return SNAKE_E_NONFINITE;
    }
    if (cp->r_link < 0.0 || !(cp->k > 0.0) || cp->c < 0.0 || cp->mu < 0.0 || !(cp->eps > 0.0)) {
        return SNAKE_E_RANGE;
    }
    return SNAKE_OK;
}

/* Bounding box of the peg centres and the largest radius; 0 if n == 0. */
static int peg_bounds(const snake_peg_t *pg, int n, double b[4], double *rmax)
{
    int i;
    b[0] = b[1] = b[2] = b[3] = 0.0;
    *rmax = 0.0;
    for (i = 0; i < n; i++) {
        if (!isfinite(pg[i].x) || !isfinite(pg[i].y) || !isfinite(pg[i].r)) {
            return -1;
        }
        if (i == 0 || pg[i].x < b[0]) b[0] = pg[i].x;
        if (i == 0 || pg[i].y < b[1]) b[1] = pg[i].y;
        if (i == 0 || pg[i].x > b[2]) b[2] = pg[i].x;
        if (i == 0 || pg[i].y > b[3]) b[3] = pg[i].y;
        if (pg[i].r > *rmax) *rmax = pg[i].r;
    }
    return n > 0;
}

long snake_world_cells_needed(const snake_peg_t *pegs, int n_pegs, double cell)
{
    double b[4], rmax, nx, ny;
    if (n_pegs < 0 || (pegs == NULL && n_pegs > 0) || !isfinite(cell) || !(cell > 0.0)) {
        return -1;
    }
    if (peg_bounds(pegs, n_pegs, b, &rmax) < 0) {
        return -1;
    }
    nx = floor((b[2] - b[0]) / cell) + 1.0;
    ny = floor((b[3] - b[1]) / cell) + 1.0;
    if (nx * ny > 1e9) {
        return -1;
    }
    return (long)(nx * ny) + 1;
}

/* 1 if v is a coordinate within the world's bounds (world.h). */
static int in_coord(double v)
{
    return fabs(v) <= SNAKE_WORLD_MAX_COORD;
}

static int in_radius(double r)
{
    return r >= 0.0 && r <= SNAKE_WORLD_MAX_RADIUS;
}

static snake_status_t check_obstacles(const snake_peg_t *pegs, int n_pegs,
                                      const snake_wall_t *walls, int n_walls)
{
    int i;
    if (n_pegs < 0 || n_walls < 0 || n_walls > SNAKE_WORLD_MAX_WALLS) {
        return SNAKE_E_RANGE;
    }
    for (i = 0; i < n_pegs; i++) {
        if (!isfinite(pegs[i].x) || !isfinite(pegs[i].y) || !isfinite(pegs[i].r)) {
            return SNAKE_E_NONFINITE;
        }
        if (!in_coord(pegs[i].x) || !in_coord(pegs[i].y) || !in_radius(pegs[i].r)) {
            return SNAKE_E_RANGE;
        }
    }
    for (i = 0; i < n_walls; i++) {
        const snake_wall_t *wl = &walls[i];
        if (!isfinite(wl->x0) || !isfinite(wl->y0) || !isfinite(wl->x1) || !isfinite(wl->y1) ||
            !isfinite(wl->r)) {
            return SNAKE_E_NONFINITE;
        }
        if (!in_coord(wl->x0) || !in_coord(wl->y0) || !in_coord(wl->x1) || !in_coord(wl->y1) ||
            !in_radius(wl->r)) {
            return SNAKE_E_RANGE;
        }
    }
    return SNAKE_OK;
}

/* The bounding box of every obstacle, grown by its radius. */
static void world_box(snake_world_t *w)
{
    int i, any = 0;
    w->bx0 = w->by0 = w->bx1 = w->by1 = 0.0;
    for (i = 0; i < w->n_pegs; i++, any = 1) {
        const snake_peg_t *q = &w->pegs[i];
        if (!any || q->x - q->r < w->bx0) w->bx0 = q->x - q->r;
        if (!any || q->y - q->r < w->by0) w->by0 = q->y - q->r;
        if (!any || q->x + q->r > w->bx1) w->bx1 = q->x + q->r;
        if (!any || q->y + q->r > w->by1) w->by1 = q->y + q->r;
    }
    for (i = 0; i < w->n_walls; i++, any = 1) {
        const snake_wall_t *q = &w->walls[i];
        const double xa = fmin(q->x0, q->x1) - q->r, xb = fmax(q->x0, q->x1) + q->r;
        const double ya = fmin(q->y0, q->y1) - q->r, yb = fmax(q->y0, q->y1) + q->r;
        if (!any || xa < w->bx0) w->bx0 = xa;
        if (!any || ya < w->by0) w->by0 = ya;
        if (!any || xb > w->bx1) w->bx1 = xb;
        if (!any || yb > w->by1) w->by1 = yb;
    }
}

/* The grid column (or row) of coordinate v from the grid's origin v0,
 * clamped to [-1, n] in floating point before the conversion (a query box
 * far off the grid, or a tiny cell, would overflow an int). */
static inline int grid_idx(double v, double v0, double cell, int n)
{
    const double u = floor((v - v0) / cell);
    return !(u >= 0.0) ? -1 : (u >= (double)n ? n : (int)u);
}

static int cell_of(const snake_world_t *w, double x, double y)
{
    int ix = grid_idx(x, w->gx0, w->cell, w->nx), iy = grid_idx(y, w->gy0, w->cell, w->ny);
    if (ix < 0) ix = 0;
    if (iy < 0) iy = 0;
    if (ix >= w->nx) ix = w->nx - 1;
    if (iy >= w->ny) iy = w->ny - 1;
    return iy * w->nx + ix;
}

/* Counting sort of the pegs by cell into cell_start / items. */
static void fill_grid(snake_world_t *w, int *cell_start, int *items)
{
    const int nc = w->nx * w->ny;
    int i;
    for (i = 0; i <= nc; i++) cell_start[i] = 0;
    for (i = 0; i < w->n_pegs; i++) cell_start[cell_of(w, w->pegs[i].x, w->pegs[i].y) + 1]++;
    for (i = 0; i < nc; i++) cell_start[i + 1] += cell_start[i];
    /* place, using cell_start[c] as the running slot, then shift back */
    for (i = 0; i < w->n_pegs; i++) {
        const int c = cell_of(w, w->pegs[i].x, w->pegs[i].y);
        items[cell_start[c]++] = i;
    }
    for (i = nc; i > 0; i--) cell_start[i] = cell_start[i - 1];
    cell_start[0] = 0;
}

snake_status_t snake_world_init(snake_world_t *w, const snake_contact_params_t *cp,
                                const snake_peg_t *pegs, int n_pegs, const snake_wall_t *walls,
                                int n_walls, double cell, int *cell_start, long cell_cap,
                                int *items)
{
    double b[4], rmax;
    long need;
    snake_status_t st;
    if (w == NULL || cp == NULL || cell_start == NULL ||
        (n_pegs > 0 && (pegs == NULL || items == NULL)) || (n_walls > 0 && walls == NULL)) {
        return SNAKE_E_NULL;
    }
    st = check_cp(cp);
    if (st == SNAKE_OK) st = check_obstacles(pegs, n_pegs, walls, n_walls);
    if (st != SNAKE_OK) return st;
    if (!isfinite(cell)) return SNAKE_E_NONFINITE;
    need = snake_world_cells_needed(pegs, n_pegs, cell);
    if (need < 0 || need > cell_cap) return SNAKE_E_RANGE;
    (void)peg_bounds(pegs, n_pegs, b, &rmax);
    w->cp = *cp;
    w->pegs = pegs;
    w->n_pegs = n_pegs;
    w->walls = walls;
    w->n_walls = n_walls;
    w->cell = cell;
    w->gx0 = b[0];
    w->gy0 = b[1];
    w->rmax = rmax;
    w->nx = (int)floor((b[2] - b[0]) / cell) + 1;
    w->ny = (int)floor((b[3] - b[1]) / cell) + 1;
    fill_grid(w, cell_start, items);
    w->cell_start = cell_start;
    w->items = items;
    world_box(w);
    return SNAKE_OK;
}

/* ------------------------------------------------------------------ */
/* One contact pair                                                    */

typedef struct {
    double C[2], t[2], v[2], om; /* link centre, tangent, centre velocity, dtheta */
    double l;
} link_t;

typedef struct {
    double fx, fy, tau; /* accumulated on the link */
    double fn_sum, fn_max, side, s, depth, energy;
    int n;
} acc_t;

/* One pair's force (fx, fy) at the surface point and its moment tau about
 * the link centre, with the normal force fn, penetration delta and normal
 * (nx, ny) for the summary. */
typedef struct {
    double fx, fy, tau, fn, delta, nx, ny;
} pair_t;

/* The law for a pair in contact: point P = C + sig t on the link axis at
 * (wx, wy) = P - q from the obstacle point q, d2 = |P - q|^2 below
 * reach^2 (reach = r_link + R); the pair's force into *pr. */
static inline void pair_law(const snake_contact_params_t *cp, const link_t *lk, double sig,
                            double wx, double wy, double d2, double reach, pair_t *pr)
{
    double d, nx, ny, rx, ry, vx, vy, vn, dd, fn, ft_x, ft_y, fx, fy, delta;
    d = sqrt(d2);
    if (d > 1e-12) {
        nx = wx / d;
        ny = wy / d;
    } else { /* on the axis: push along the link's left normal */
        nx = -lk->t[1];
        ny = lk->t[0];
    }
    delta = reach - d;
    rx = sig * lk->t[0] - cp->r_link * nx; /* arm to the surface point */
    ry = sig * lk->t[1] - cp->r_link * ny;
    vx = lk->v[0] - lk->om * ry;
    vy = lk->v[1] + lk->om * rx;
    vn = vx * nx + vy * ny;
    dd = -vn;
    fn = cp->k * delta * (1.0 + cp->c * dd);
    if (fn < 0.0) fn = 0.0; /* never pulling */
    ft_x = 0.0;
    ft_y = 0.0;
    if (cp->mu > 0.0 && fn > 0.0) {
        const double tx = vx - vn * nx, ty = vy - vn * ny;
        const double sc = -cp->mu * fn / sqrt(tx * tx + ty * ty + cp->eps * cp->eps);
        ft_x = sc * tx;
        ft_y = sc * ty;
    }
    fx = fn * nx + ft_x;
    fy = fn * ny + ft_y;
    pr->fx = fx;
    pr->fy = fy;
    pr->tau = rx * fy - ry * fx;
    pr->fn = fn;
    pr->delta = delta;
    pr->nx = nx;
    pr->ny = ny;
}

/* The pair: point P = C + sig t on the link axis, obstacle point q (radius
 * R). 0 if they are apart, else 1 with the pair's force in *pr. */
static inline int pair_eval(const snake_contact_params_t *cp, const link_t *lk, double sig,
                            double qx, double qy, double R, pair_t *pr)
{
    const double px = lk->C[0] + sig * lk->t[0], py = lk->C[1] + sig * lk->t[1];
    const double wx = px - qx, wy = py - qy;
    const double d2 = wx * wx + wy * wy, reach = cp->r_link + R;
    if (d2 >= reach * reach) {
        return 0;
    }
    pair_law(cp, lk, sig, wx, wy, d2, reach, pr);
    return 1;
}

/* The pair (pair_eval) added to *a, and with full its summary (n, fn_sum,
 * energy, depth, the largest's s and side); inline, so that the right-hand
 * side's form (full 0) keeps only the force. */
static inline void pair_force(const snake_contact_params_t *cp, const link_t *lk, double sig,
                              double qx, double qy, double R, acc_t *a, int full)
{
    pair_t pr;
    if (!pair_eval(cp, lk, sig, qx, qy, R, &pr)) return;
    a->fx += pr.fx;
    a->fy += pr.fy;
    a->tau += pr.tau;
    if (!full) return;
    a->n++;
    a->fn_sum += pr.fn;
    a->energy += 0.5 * cp->k * pr.delta * pr.delta;
    if (pr.delta > a->depth) a->depth = pr.delta;
    if (pr.fn >= a->fn_max) {
        a->fn_max = pr.fn;
        a->s = sig;
        /* obstacle on the left: n (from obstacle to link) points right */
        a->side = (pr.nx * -lk->t[1] + pr.ny * lk->t[0]) < 0.0 ? 1.0 : -1.0;
    }
}

/* Closest parameter on the link axis to (qx, qy), clamped to [-l, l]. */
static double axis_param(const link_t *lk, double qx, double qy)
{
    double sg = (qx - lk->C[0]) * lk->t[0] + (qy - lk->C[1]) * lk->t[1];
    return sg < -lk->l ? -lk->l : (sg > lk->l ? lk->l : sg);
}

static void wall_pairs(const snake_contact_params_t *cp, const link_t *lk, const snake_wall_t *wl,
                       acc_t *a, int full)
{
    const double ex = wl->x1 - wl->x0, ey = wl->y1 - wl->y0, e2 = ex * ex + ey * ey;
    int end;
    if (ex == 0.0 && ey == 0.0) { /* zero length: a peg (world.h), as peg_pair */
        pair_force(cp, lk, axis_param(lk, wl->x0, wl->y0), wl->x0, wl->y0, wl->r, a, full);
        return;
    }
    for (end = -1; end <= 1; end += 2) { /* link ends against the wall segment */
        const double px = lk->C[0] + end * lk->l * lk->t[0], py = lk->C[1] + end * lk->l * lk->t[1];
        double u = e2 > 0.0 ? ((px - wl->x0) * ex + (py - wl->y0) * ey) / e2 : 0.0;
        u = u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
        pair_force(cp, lk, end * lk->l, wl->x0 + u * ex, wl->y0 + u * ey, wl->r, a, full);
    }
    for (end = 0; end < 2; end++) { /* wall ends against the link's side */
        const double qx = end ? wl->x1 : wl->x0, qy = end ? wl->y1 : wl->y0;
        const double sg = axis_param(lk, qx, qy);
        if (sg > -lk->l && sg < lk->l) pair_force(cp, lk, sg, qx, qy, wl->r, a, full);
    }
}

/* Calls fn for each peg index in the grid cells that the box
 * [x0, x1] x [y0, y1] overlaps. */
#define GRID_FOR(w, x0, x1, y0, y1, BODY)                                            \
    do {                                                                             \
        const int ix0_ = grid_idx((x0), (w)->gx0, (w)->cell, (w)->nx);               \
        const int ix1_ = grid_idx((x1), (w)->gx0, (w)->cell, (w)->nx);               \
        const int iy0_ = grid_idx((y0), (w)->gy0, (w)->cell, (w)->ny);               \
        const int iy1_ = grid_idx((y1), (w)->gy0, (w)->cell, (w)->ny);               \
        int ix_, iy_, j_;                                                            \
        for (iy_ = (iy0_ < 0 ? 0 : iy0_); iy_ <= iy1_ && iy_ < (w)->ny; iy_++) {     \
            for (ix_ = (ix0_ < 0 ? 0 : ix0_); ix_ <= ix1_ && ix_ < (w)->nx; ix_++) { \
                const int c_ = iy_ * (w)->nx + ix_;                                  \
                for (j_ = (w)->cell_start[c_]; j_ < (w)->cell_start[c_ + 1]; j_++) { \
                    const int pi = (w)->items[j_];                                   \
                    BODY                                                             \
                }                                                                    \
            }                                                                        \
        }                                                                            \
    } while (0)

/* Squared distance from (qx, qy) to the link axis, and its parameter. */
static inline double axis_dist2(const link_t *lk, double qx, double qy, double *sig)
{
    const double sg = axis_param(lk, qx, qy);
    const double dx = lk->C[0] + sg * lk->t[0] - qx, dy = lk->C[1] + sg * lk->t[1] - qy;
    *sig = sg;
    return dx * dx + dy * dy;
}

/* Peg i against link lk; the cheap distance test first (most pegs miss). */
static inline void peg_pair(const snake_world_t *w, const link_t *lk, int i, acc_t *a, int full)
{
    const snake_peg_t *q = &w->pegs[i];
    const double reach = w->cp.r_link + q->r;
    double sig;
    if (axis_dist2(lk, q->x, q->y, &sig) < reach * reach) {
        pair_force(&w->cp, lk, sig, q->x, q->y, q->r, a, full);
    }
}

/* 1 if (px, py) is within the margin, less the rounding slack, of joint
 * point j at the build (model_internal.h). */
static inline int joint_ok(const snake_model__verlet_t *vl, int j, double px, double py)
{
    const double m = SNAKE_MODEL__VERLET_MARGIN - SNAKE_MODEL__VERLET_SLACK;
    const double dx = px - vl->jx[j], dy = py - vl->jy[j];
    return dx * dx + dy * dy <= m * m;
}

/* 1 if link k may use its Verlet list: both ends near their joint points. */
static int verlet_ok(const snake_model__verlet_t *vl, int k, const link_t *lk)
{
    return vl->valid && !vl->over[k] &&
           joint_ok(vl, k, lk->C[0] - lk->l * lk->t[0], lk->C[1] - lk->l * lk->t[1]) &&
           joint_ok(vl, k + 1, lk->C[0] + lk->l * lk->t[0], lk->C[1] + lk->l * lk->t[1]);
}

/* The pegs of link k's list: the same tests as peg_pair (reach2 is its
 * reach * reach). */
static inline void listed_pairs(const snake_world_t *w, const snake_model__verlet_t *vl, int k,
                                const link_t *lk, acc_t *a, int full)
{
    int i;
    for (i = vl->start[k]; i < vl->start[k + 1]; i++) {
        const snake_model__cand_t *q = &vl->pool[i];
        double sig;
        if (axis_dist2(lk, q->x, q->y, &sig) < q->reach2) {
            pair_force(&w->cp, lk, sig, q->x, q->y, q->r, a, full);
        }
    }
}

/* The pegs near link lk from the grid. */
static void grid_pairs(const snake_world_t *w, const link_t *lk, acc_t *a, int full)
{
    const double g = w->cp.r_link + w->rmax;
    const double ax = fabs(lk->t[0]) * lk->l + g, ay = fabs(lk->t[1]) * lk->l + g;
    GRID_FOR(w, lk->C[0] - ax, lk->C[0] + ax, lk->C[1] - ay, lk->C[1] + ay,
             peg_pair(w, lk, pi, a, full););
}

/* Every pair of link k: pegs from its Verlet list or the grid, then the walls. */
static inline void link_contacts(const snake_world_t *w, const snake_model__verlet_t *vl, int k,
                                 const link_t *lk, acc_t *a, int full)
{
    int i;
    if (vl != NULL && verlet_ok(vl, k, lk)) {
        listed_pairs(w, vl, k, lk, a, full);
    } else if (w->n_pegs > 0) {
        grid_pairs(w, lk, a, full);
    }
    for (i = 0; i < w->n_walls; i++) wall_pairs(&w->cp, lk, &w->walls[i], a, full);
}

/* 1 if the robot's bounding circle (centre of mass, radius N l + r_link)
 * can touch the world's obstacle box. */
static int near_world(const snake_model_params_t *p, const snake_world_t *w, const double *x)
{
    const double R = (double)p->n * p->l + w->cp.r_link;
    const double cx = x[p->n], cy = x[p->n + 1];
    if (w->n_pegs == 0 && w->n_walls == 0) return 0;
    return cx + R >= w->bx0 && cx - R <= w->bx1 && cy + R >= w->by0 && cy - R <= w->by1;
}

/* Contact forces on every link from its state (and the per-link summary if
 * out is not NULL). */
static void link_forces(const snake_world_t *w, const snake_model__verlet_t *vl, int n, double l,
                        const double *X, const double *Y, const double *dX, const double *dY,
                        const double *s, const double *c, const double *om, double *fx, double *fy,
                        double *tau, snake_link_contact_t *out, double *energy, double *depth)
{
    int k;
    for (k = 0; k < n; k++) {
        link_t lk;
        acc_t a = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0};
        lk.C[0] = X[k];
        lk.C[1] = Y[k];
        lk.t[0] = c[k];
        lk.t[1] = s[k];
        lk.v[0] = dX[k];
        lk.v[1] = dY[k];
        lk.om = om[k];
        lk.l = l;
        link_contacts(w, vl, k, &lk, &a, 1);
        fx[k] = a.fx;
        fy[k] = a.fy;
        tau[k] = a.tau;
        if (out != NULL) {
            out[k].n = a.n;
            out[k].f = a.fn_sum;
            out[k].side = a.n > 0 ? a.side : 0.0;
            out[k].s = a.n > 0 ? a.s : 0.0;
            out[k].depth = a.depth;
        }
        if (energy != NULL) *energy += a.energy;
        if (depth != NULL && a.depth > *depth) *depth = a.depth;
    }
}

/* The running sums of the link centres of the solver's links lv and their
 * means (the first pass of snake_model__link_state, the same operations). */
static void centre_sums(const snake_model__links_t *lv, double *X, double *Y, double *m)
{
    const int n = lv->n;
    const double *s = lv->s, *c = lv->c;
    double y1 = 0.0, y2 = 0.0, m1 = 0.0, m2 = 0.0;
    int k;
    X[0] = 0.0;
    Y[0] = 0.0;
    for (k = 1; k < n; k++) {
        y1 -= c[k - 1] + c[k];
        y2 -= s[k - 1] + s[k];
        X[k] = y1;
        Y[k] = y2;
        m1 += y1;
        m2 += y2;
    }
    m[0] = m1 / (double)n;
    m[1] = m2 / (double)n;
}

/* Link k of the solver's links lv with centre (cx, cy), and its centre
 * velocity as the solver computes it (the same expressions). */
static inline void link_of(const snake_model__links_t *lv, int k, double cx, double cy, link_t *lk)
{
    lk->C[0] = cx;
    lk->C[1] = cy;
    lk->t[0] = lv->c[k];
    lk->t[1] = lv->s[k];
    lk->v[0] = lv->l * (lv->ex[k] - lv->mx) + lv->dpx;
    lk->v[1] = -lv->l * (lv->ey[k] - lv->my) + lv->dpy;
    lk->om = lv->om[k];
    lk->l = lv->l;
}

/* Link k (centre cx, cy) from the grid, then the walls, into f. */
static void link_general(const snake_world_t *w, const snake_model__links_t *lv, int k, double cx,
                         double cy, double f[3])
{
    link_t lk;
    acc_t a;
    int i;
    a.fx = a.fy = a.tau = 0.0;
    link_of(lv, k, cx, cy, &lk);
    if (w->n_pegs > 0) grid_pairs(w, &lk, &a, 0);
    for (i = 0; i < w->n_walls; i++) wall_pairs(&w->cp, &lk, &w->walls[i], &a, 0);
    f[0] = a.fx;
    f[1] = a.fy;
    f[2] = a.tau;
}

/* A pair that passed the distance test (listed_links): link k, candidate
 * i, the axis parameter sig. */
typedef struct {
    int k, i;
    double sig;
} hit_t;

/* Hit h on link k (centre cx, cy): its force and moment added to fx, fy,
 * tau (pair_force's sums; pair_eval repeats the test, which it passes). */
static inline void hit_force(const snake_world_t *w, const snake_model__verlet_t *vl,
                             const snake_model__links_t *lv, const hit_t *h, double cx, double cy,
                             double *fx, double *fy, double *tau)
{
    const snake_model__cand_t *q = &vl->pool[h->i];
    const int k = h->k;
    link_t lk;
    pair_t pr;
    link_of(lv, k, cx, cy, &lk);
    if (pair_eval(&w->cp, &lk, h->sig, q->x, q->y, q->r, &pr)) {
        fx[k] += pr.fx;
        fy[k] += pr.fy;
        tau[k] += pr.tau;
    }
}

/* The listed links (model_internal.h, snake_model__world_link_forces), in
 * two passes so that the first keeps everything in registers: (1) the
 * centres made in place in X, Y (from the running sums), the lists checked
 * at the n + 1 joint points, the tests of axis_dist2 on each listed link's
 * candidates, the pairs that pass kept in hits; (2) the law on those pairs,
 * summed per link in candidate order from 0 (pair_force's sums, so the same
 * bits). A link whose list is not valid goes through link_general (the
 * grid). */
static void listed_links(const snake_world_t *w, const snake_model__verlet_t *vl,
                         const snake_model__links_t *lv, double *X, double *Y, double m1, double m2,
                         double *fx, double *fy, double *tau)
{
    hit_t hits[SNAKE_MODEL__VERLET_POOL];
    int gen[MAXN], nh = 0, ng = 0, k, i;
    const int n = lv->n, *start = vl->start;
    const double l = lv->l, *s = lv->s, *c = lv->c, px = lv->px, py = lv->py;
    double cx1 = -l * (X[0] - m1) + px, cy1 = -l * (Y[0] - m2) + py;
    int ok = joint_ok(vl, 0, cx1 - l * c[0], cy1 - l * s[0]);
    for (k = 0; k < n; k++) {
        const double cx = cx1, cy = cy1, tc = c[k], ts = s[k];
        int ok1, listed;
        if (k + 1 < n) {
            cx1 = -l * (X[k + 1] - m1) + px;
            cy1 = -l * (Y[k + 1] - m2) + py;
            ok1 = joint_ok(vl, k + 1, cx1 - l * c[k + 1], cy1 - l * s[k + 1]);
        } else {
            ok1 = joint_ok(vl, n, cx + l * tc, cy + l * ts);
        }
        X[k] = cx;
        Y[k] = cy;
        fx[k] = fy[k] = tau[k] = 0.0;
        listed = ok && ok1 && !vl->over[k];
        ok = ok1;
        if (!listed) {
            gen[ng++] = k;
            continue;
        }
        for (i = start[k]; i < start[k + 1]; i++) {
            const snake_model__cand_t *q = &vl->pool[i];
            double sg = (q->x - cx) * tc + (q->y - cy) * ts, dx, dy;
            sg = sg < -l ? -l : (sg > l ? l : sg);
            dx = cx + sg * tc - q->x;
            dy = cy + sg * ts - q->y;
            if (dx * dx + dy * dy < q->reach2) {
                hits[nh].k = k;
                hits[nh].i = i;
                hits[nh].sig = sg;
                nh++;
            }
        }
    }
    for (i = 0; i < nh; i++) {
        hit_force(w, vl, lv, &hits[i], X[hits[i].k], Y[hits[i].k], fx, fy, tau);
    }
    for (i = 0; i < ng; i++) {
        double f[3];
        k = gen[i];
        link_general(w, lv, k, X[k], Y[k], f);
        fx[k] = f[0];
        fy[k] = f[1];
        tau[k] = f[2];
    }
}

/* The right-hand side's form of link_forces for the fast solver: the forces
 * and moments only (the same bits), with the summary compiled out; the
 * centres those of snake_model__link_state (the same operations). With
 * valid Verlet lists and no walls, listed_links; else link_general (the
 * grid and the walls) for every link. */
void snake_model__world_link_forces(const snake_world_t *w, const snake_model__verlet_t *vl,
                                    const snake_model__links_t *lv, double *fx, double *fy,
                                    double *tau)
{
    double X[MAXN], Y[MAXN], m[2], f[3];
    const int n = lv->n;
    int k;
    if (n < 2 || n > MAXN) return; /* (checked already) */
    centre_sums(lv, X, Y, m);
    if (vl != NULL && vl->valid && w->n_walls == 0) {
        listed_links(w, vl, lv, X, Y, m[0], m[1], fx, fy, tau);
        return;
    }
    for (k = 0; k < n; k++) {
        link_general(w, lv, k, -lv->l * (X[k] - m[0]) + lv->px, -lv->l * (Y[k] - m[1]) + lv->py, f);
        fx[k] = f[0];
        fy[k] = f[1];
        tau[k] = f[2];
    }
}

/* Contact forces at state x (and the per-link summary if out is not NULL). */
static void world_forces(const snake_model_params_t *p, const snake_world_t *w,
                         const snake_model__verlet_t *vl, const double *x, const double *s,
                         const double *c, double *fx, double *fy, double *tau,
                         snake_link_contact_t *out, double *energy, double *depth)
{
    double X[MAXN], Y[MAXN], dX[MAXN], dY[MAXN];
    const int n = p->n;
    if (n < 2 || n > MAXN) return;
    snake_model__link_state(p, x, s, c, X, Y, dX, dY);
    link_forces(w, vl, n, p->l, X, Y, dX, dY, s, c, x + n + 2, fx, fy, tau, out, energy, depth);
}

snake_status_t snake_model__rhs_world_unchecked(const snake_model_params_t *p,
                                                const snake_world_t *w,
                                                const snake_model__verlet_t *vl, const double *x,
                                                const double *u, double *dx)
{
    double s[MAXN], c[MAXN], fx[MAXN], fy[MAXN], tau[MAXN];
    snake_model__ext_t ext;
    const int n = p->n;
    if (w == NULL || !near_world(p, w, x) || n < 2 || n > MAXN) {
        return snake_model__rhs_unchecked(p, x, u, dx);
    }
    if (p->solver != SNAKE_SOLVER_DENSE) {
        /* the contacts inside the solver's first pass (same bits) */
        return snake_model__rhs_fast_world(p, w, vl, x, u, dx);
    }
    snake_model__sincos(n, x, s, c);
    world_forces(p, w, vl, x, s, c, fx, fy, tau, NULL, NULL, NULL);
    ext.fx = fx;
    ext.fy = fy;
    ext.tau = tau;
    ext.s = s;
    ext.c = c;
    return snake_model__rhs_dense(p, x, u, &ext, dx);
}

static snake_status_t check_state(const snake_model_params_t *p, const double *x)
{
    snake_status_t st = snake_model_params_check(p);
    if (st != SNAKE_OK) return st;
    if (x == NULL) return SNAKE_E_NULL;
    if (!snake_model__all_finite(x, SNAKE_SIM_STATE_LEN(p->n))) return SNAKE_E_NONFINITE;
    return SNAKE_OK;
}

snake_status_t snake_model_rhs_world(const snake_model_params_t *p, const snake_world_t *w,
                                     double t, const double *x, const double *u, double *dx)
{
    snake_status_t st = check_state(p, x);
    (void)t;
    if (st != SNAKE_OK) return st;
    if (u == NULL || dx == NULL) return SNAKE_E_NULL;
    if (!snake_model__all_finite(u, p->n - 1)) return SNAKE_E_NONFINITE;
    return snake_model__rhs_world_unchecked(p, w, NULL, x, u, dx);
}

snake_status_t snake_model_contact_forces(const snake_model_params_t *p, const snake_world_t *w,
                                          const double *x, double *fx, double *fy, double *tau)
{
    double s[MAXN], c[MAXN];
    int k;
    snake_status_t st = check_state(p, x);
    if (st != SNAKE_OK) return st;
    if (w == NULL || fx == NULL || fy == NULL || tau == NULL) return SNAKE_E_NULL;
    if (p->n < 2 || p->n > MAXN) return SNAKE_E_RANGE;
    if (!near_world(p, w, x)) {
        for (k = 0; k < p->n; k++) fx[k] = fy[k] = tau[k] = 0.0;
        return SNAKE_OK;
    }
    snake_model__sincos(p->n, x, s, c);
    world_forces(p, w, NULL, x, s, c, fx, fy, tau, NULL, NULL, NULL);
    return SNAKE_OK;
}

snake_status_t snake_model_contacts(const snake_model_params_t *p, const snake_world_t *w,
                                    const double *x, snake_link_contact_t *out, double *energy,
                                    double *max_depth)
{
    double s[MAXN], c[MAXN], fx[MAXN], fy[MAXN], tau[MAXN], e = 0.0, dmax = 0.0;
    int k;
    snake_status_t st = check_state(p, x);
    if (st != SNAKE_OK) return st;
    if (w == NULL || out == NULL) return SNAKE_E_NULL;
    if (p->n < 2 || p->n > MAXN) return SNAKE_E_RANGE;
    if (near_world(p, w, x)) {
        snake_model__sincos(p->n, x, s, c);
        world_forces(p, w, NULL, x, s, c, fx, fy, tau, out, &e, &dmax);
    } else {
        for (k = 0; k < p->n; k++) {
            out[k].n = 0;
            out[k].f = out[k].side = out[k].s = out[k].depth = 0.0;
        }
    }
    if (energy != NULL) *energy = e;
    if (max_depth != NULL) *max_depth = dmax;
    return SNAKE_OK;
}

/* Link k's list into vl's pool from m on; returns the new end, or m with
 * over[k] set if the pool is full. */
static int verlet_link(const snake_world_t *w, const link_t *lk, double g, double gm,
                       snake_model__verlet_t *vl, int k, int m)
{
    const double ax = fabs(lk->t[0]) * lk->l + g, ay = fabs(lk->t[1]) * lk->l + g;
    const int m0 = m;
    vl->over[k] = 0;
    GRID_FOR(w, lk->C[0] - ax, lk->C[0] + ax, lk->C[1] - ay, lk->C[1] + ay, {
        const snake_peg_t *q = &w->pegs[pi];
        const double reach = gm + q->r;
        const double rc = w->cp.r_link + q->r;
        double sig;
        /* every peg that a segment within the margin of this one can touch */
        if (axis_dist2(lk, q->x, q->y, &sig) <= reach * reach) {
            if (m < SNAKE_MODEL__VERLET_POOL) {
                snake_model__cand_t *cd = &vl->pool[m];
                cd->x = q->x;
                cd->y = q->y;
                cd->r = q->r;
                cd->reach2 = rc * rc;
            } else {
                vl->over[k] = 1;
            }
            m++;
        }
    });
    return vl->over[k] ? m0 : m;
}

/* Builds the Verlet lists at state x (model_internal.h). */
void snake_model__verlet_build(const snake_model_params_t *p, const snake_world_t *w,
                               const double *x, snake_model__verlet_t *vl)
{
    double s[MAXN], c[MAXN], X[MAXN], Y[MAXN], dX[MAXN], dY[MAXN];
    const int n = p->n;
    const double g = w->cp.r_link + w->rmax + SNAKE_MODEL__VERLET_MARGIN;
    const double gm = w->cp.r_link + SNAKE_MODEL__VERLET_MARGIN;
    int k, m = 0;
    vl->valid = 0;
    if (n < 2 || n > MAXN || w->n_pegs == 0 || !near_world(p, w, x)) return;
    snake_model__sincos(n, x, s, c);
    snake_model__link_state(p, x, s, c, X, Y, dX, dY);
    for (k = 0; k < n; k++) {
        link_t lk;
        lk.C[0] = X[k];
        lk.C[1] = Y[k];
        lk.t[0] = c[k];
        lk.t[1] = s[k];
        lk.l = p->l;
        vl->start[k] = m;
        m = verlet_link(w, &lk, g, gm, vl, k, m);
        vl->jx[k] = X[k] - p->l * c[k];
        vl->jy[k] = Y[k] - p->l * s[k];
    }
    vl->start[n] = m;
    vl->jx[n] = X[n - 1] + p->l * c[n - 1];
    vl->jy[n] = Y[n - 1] + p->l * s[n - 1];
    vl->valid = 1;
}
