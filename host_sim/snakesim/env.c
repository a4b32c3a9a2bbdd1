/* SPDX-License-Identifier: MIT
 * env.c - snakesim's world (env.h): the scenario's obstacles, the world the
 * model sees, and what the robot senses of it. The random fields are in
 * env_fields.c, the obstacle file in env_obstacles.c (env_internal.h).
 */
#include "env.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "env_internal.h"

/* Squared distance from (x, y) to the robot's initial straight body axis
 * (|x| <= body, y = 0). */
static double body_d2(double x, double y, double body)
{
    const double cx = x < -body ? -body : (x > body ? body : x);
    return (x - cx) * (x - cx) + y * y;
}

/* 1 if a peg (x, y, r) would touch the robot's initial straight body with
 * 2 cm to spare (env.h): a scenario leaves such pegs out, a file's are
 * refused. */
int sim_env_on_start_body(double x, double y, double r, double body, double r_link)
{
    const double m = r + r_link + 0.02;
    return body_d2(x, y, body) < m * m;
}

/* Squared distance from (px, py) to the segment a-b. */
static double seg_d2(double ax, double ay, double bx, double by, double px, double py)
{
    const double ex = bx - ax, ey = by - ay, e2 = ex * ex + ey * ey;
    double u = e2 > 0.0 ? ((px - ax) * ex + (py - ay) * ey) / e2 : 0.0, dx, dy;
    u = u < 0.0 ? 0.0 : (u > 1.0 ? 1.0 : u);
    dx = ax + u * ex - px;
    dy = ay + u * ey - py;
    return dx * dx + dy * dy;
}

/* The wall's test of on_start_body: the distance between two segments, 0
 * if the wall crosses the body's axis. */
int sim_env_wall_on_start_body(const snake_wall_t *w, double body, double r_link)
{
    const double m = w->r + r_link + 0.02;
    double d2;
    if ((w->y0 <= 0.0) != (w->y1 <= 0.0)) {
        const double x = w->x0 + (w->x1 - w->x0) * (-w->y0 / (w->y1 - w->y0));
        if (fabs(x) <= body) return 1;
    }
    d2 = fmin(body_d2(w->x0, w->y0, body), body_d2(w->x1, w->y1, body));
    d2 = fmin(d2, seg_d2(w->x0, w->y0, w->x1, w->y1, -body, 0.0));
    d2 = fmin(d2, seg_d2(w->x0, w->y0, w->x1, w->y1, body, 0.0));
    return d2 < m * m;
}

int sim_env_add_peg(snake_sim_env_t *e, double x, double y, double r)
{
    if (e->n_pegs >= SNAKE_SIM_MAX_PEGS) return 0;
    e->pegs[e->n_pegs].x = x;
    e->pegs[e->n_pegs].y = y;
    e->pegs[e->n_pegs].r = r;
    e->n_pegs++;
    return 1;
}

int sim_env_add_wall(snake_sim_env_t *e, const double v[5])
{
    snake_wall_t *w;
    if (e->n_walls >= SNAKE_WORLD_MAX_WALLS) return 0;
    w = &e->walls[e->n_walls++];
    w->x0 = v[0];
    w->y0 = v[1];
    w->x1 = v[2];
    w->y1 = v[3];
    w->r = v[4];
    return 1;
}

static snake_status_t build_scenario(snake_sim_env_t *e, const snake_sim_opts_t *o, char *err,
                                     size_t errlen)
{
    const double head = o->links * o->half_length;
    if (o->scenario == SNAKE_SC_PEG_FIELD) {
        const double x0 = -head - 0.5, len = 2.0 * head + 0.5 + o->field_length;
        if (o->seed >= 0 && o->density * len * 6.0 > SNAKE_SIM_MAX_RANDOM_PEGS) {
            snprintf(err, errlen,
                     "--density %g over a %.1f m x 6 m field asks for %.0f pegs, at most %d",
                     o->density, len, o->density * len * 6.0, SNAKE_SIM_MAX_RANDOM_PEGS);
            return SNAKE_E_RANGE;
        }
        if (o->seed >= 0 && o->field_gen == SNAKE_SIM_FIELD_CLUSTERED)
            sim_env_clustered_field(e, x0, len, o->density, o->seed, head, o->link_radius);
        else if (o->seed >= 0)
            sim_env_random_field(e, x0, len, o->density, o->seed, head, o->link_radius);
        else
            sim_env_lattice(e, x0, len, head, o->link_radius);
        e->x_goal = head + o->field_length;
    } else if (o->scenario == SNAKE_SC_CORRIDOR) {
        const double y = 0.5 * o->corridor_width;
        const double a[5] = {-head - 30.0, y, head + 30.0, y, 0.0};
        const double b[5] = {-head - 30.0, -y, head + 30.0, -y, 0.0};
        (void)sim_env_add_wall(e, a);
        (void)sim_env_add_wall(e, b);
        e->x_goal = head + 29.0; /* (the concertina gait travels towards -x) */
    }
    return SNAKE_OK;
}

static double file_goal(const snake_sim_env_t *e)
{
    double g = -1e300;
    int i;
    for (i = 0; i < e->n_pegs; ++i) g = fmax(g, e->pegs[i].x);
    for (i = 0; i < e->n_walls; ++i) g = fmax(g, fmax(e->walls[i].x0, e->walls[i].x1));
    return g;
}

static snake_status_t env_setup(snake_sim_env_t *e, const snake_sim_opts_t *o, char *err,
                                size_t errlen)
{
    snake_contact_params_t cp;
    snake_status_t st;
    long need;
    if (e == NULL || o == NULL || err == NULL || errlen == 0u) return SNAKE_E_NULL;
    e->n_pegs = e->n_walls = 0;
    e->x_goal = 0.0;
    e->pen = e->pen_max = e->energy = e->f_max = 0.0;
    e->rng = 0x9e3779b9u ^ (uint32_t)(o->seed + 1);
    st = build_scenario(e, o, err, errlen);
    if (st != SNAKE_OK) return st;
    if (o->obstacles != NULL) {
        const sim_env_reader_t rd = {o->obstacles, o->links * o->half_length, o->link_radius};
        st = sim_env_load_file(e, &rd, err, errlen);
        if (st != SNAKE_OK) return st;
        if (o->scenario != SNAKE_SC_PEG_FIELD && o->scenario != SNAKE_SC_CORRIDOR)
            e->x_goal = file_goal(e);
    }
    e->has_world = e->n_pegs + e->n_walls > 0;
    e->on = snake_sim_env_columns(o);
    memset(e->truth, 0, sizeof e->truth);
    memset(e->fc, 0, sizeof e->fc);
    memset(e->sc, 0, sizeof e->sc);
    memset(e->sd, 0, sizeof e->sd);
    memset(e->u, 0, sizeof e->u);
    if (!e->has_world) return SNAKE_OK;
    (void)snake_contact_params_default(&cp);
    cp.r_link = o->link_radius;
    cp.mu = o->mu_obstacle;
    cp.k = o->k_contact;
    cp.c = o->c_contact;
    need = snake_world_cells_needed(e->pegs, e->n_pegs, 0.26);
    if (need < 0 || need > SNAKE_SIM_MAX_CELLS) {
        snprintf(err, errlen,
                 "obstacles: the pegs spread over too large an area for the grid "
                 "(%s%ld cells of 0.26 m, at most %d)",
                 need < 0 ? "over " : "", need < 0 ? 1000000000L : need, SNAKE_SIM_MAX_CELLS);
        return SNAKE_E_RANGE;
    }
    st = snake_world_init(&e->world, &cp, e->pegs, e->n_pegs, e->walls, e->n_walls, 0.26, e->cells,
                          SNAKE_SIM_MAX_CELLS, e->items);
    if (st != SNAKE_OK) {
        snprintf(err, errlen, "obstacles: the model refused the world: %s",
                 snake_model_strerror(st));
        return SNAKE_E_RANGE;
    }
    return SNAKE_OK;
}

int snake_sim_env_columns(const snake_sim_opts_t *o)
{
    return o->scenario == SNAKE_SC_PEG_FIELD || o->scenario == SNAKE_SC_CORRIDOR ||
           o->obstacles != NULL || o->contact_log;
}

snake_status_t snake_sim_env_setup(snake_sim_env_t *e, const snake_sim_opts_t *o, char *err,
                                   size_t errlen)
{
    snake_status_t st = env_setup(e, o, err, errlen);
    char *c;
    if (st != SNAKE_OK && st != SNAKE_E_NULL) { /* an echoed path or row stays one line */
        for (c = err; *c != '\0'; ++c) {
            if ((unsigned char)*c < 0x20u || *c == 0x7f) *c = '?';
        }
    }
    return st;
}

const snake_world_t *snake_sim_env_world(const snake_sim_env_t *e)
{
    return (e != NULL && e->has_world) ? &e->world : NULL;
}

void snake_sim_env_sense(snake_sim_env_t *e, const snake_sim_opts_t *o,
                         const snake_model_params_t *p, const double *x)
{
    int k;
    e->pen = 0.0;
    if (!e->has_world ||
        snake_model_contacts(p, &e->world, x, e->truth, NULL, &e->pen) != SNAKE_OK) {
        for (k = 0; k < p->n; ++k) e->fc[k] = e->sc[k] = e->sd[k] = 0.0;
        return;
    }
    if (e->pen > e->pen_max) e->pen_max = e->pen;
    for (k = 0; k < p->n; ++k) {
        if (e->truth[k].f > e->f_max) e->f_max = e->truth[k].f;
        double f = e->truth[k].f, s = e->truth[k].s;
        if (o->contact_noise > 0.0) {
            f += o->contact_noise * sim_env_gauss(&e->rng);
            s += 0.005 * sim_env_gauss(&e->rng);
        }
        if (s > p->l) s = p->l;
        if (s < -p->l) s = -p->l;
        if (e->truth[k].n > 0 && f > o->contact_threshold) {
            e->fc[k] = f;
            e->sc[k] = s;
            e->sd[k] = e->truth[k].side;
        } else {
            e->fc[k] = e->sc[k] = e->sd[k] = 0.0;
        }
    }
}

void snake_sim_env_energy(snake_sim_env_t *e, int nj, const double *u, const double *dphi0,
                          const double *dphi1, double dt)
{
    double acc = 0.0;
    int i;
    for (i = 0; i < nj; ++i) {
        acc += 0.5 * fabs(u[i]) * (fabs(dphi0[i]) + fabs(dphi1[i]));
        e->u[i] = u[i];
    }
    e->energy += acc * dt;
}

void snake_sim_env_scan(const snake_sim_env_t *e, double hx, double hy, double hc, double hs,
                        double range, void (*fn)(void *ctx, double x, double y, double r),
                        void *ctx)
{
    int i;
    for (i = 0; i < e->n_pegs; ++i) {
        const double dx = e->pegs[i].x - hx, dy = e->pegs[i].y - hy;
        if (dx * dx + dy * dy <= range * range && dx * hc + dy * hs >= 0.0) {
            fn(ctx, e->pegs[i].x, e->pegs[i].y, e->pegs[i].r);
        }
    }
    for (i = 0; i < e->n_walls; ++i) {
        const snake_wall_t *w = &e->walls[i];
        const double len = hypot(w->x1 - w->x0, w->y1 - w->y0);
        const int m = (int)floor(len / 0.1);
        int j;
        for (j = 0; j <= m; ++j) {
            const double u = m > 0 ? (double)j / m : 0.0;
            const double x = w->x0 + u * (w->x1 - w->x0), y = w->y0 + u * (w->y1 - w->y0);
            const double dx = x - hx, dy = y - hy;
            if (dx * dx + dy * dy <= range * range && dx * hc + dy * hs >= 0.0) fn(ctx, x, y, w->r);
        }
    }
}
