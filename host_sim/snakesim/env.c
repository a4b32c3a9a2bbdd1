/*
 * env.c - snakesim's world (env.h).
 */
#include "env.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim_out.h"

static uint32_t xorshift(uint32_t *s)
{
    uint32_t x = *s;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    *s = x;
    return x;
}

static double uniform(uint32_t *s)
{
    return (double)(xorshift(s) >> 8) / 16777216.0;
}

static double gauss(uint32_t *s)
{
    double u1 = uniform(s), u2 = uniform(s);
    if (u1 < 1e-12) u1 = 1e-12;
    return sqrt(-2.0 * log(u1)) * cos(2.0 * 3.14159265358979323846 * u2);
}

/* 1 if a peg (x, y, r) would touch the robot's initial straight body
 * (|x| <= body, y = 0) with 2 cm to spare: such pegs are left out. */
static int on_start_body(double x, double y, double r, double body, double r_link)
{
    const double cx = x < -body ? -body : (x > body ? body : x);
    const double m = r + r_link + 0.02;
    return (x - cx) * (x - cx) + y * y < m * m;
}

static int add_peg(snake_sim_env_t *e, double x, double y, double r)
{
    if (e->n_pegs >= SNAKE_SIM_MAX_PEGS) return 0;
    e->pegs[e->n_pegs].x = x;
    e->pegs[e->n_pegs].y = y;
    e->pegs[e->n_pegs].r = r;
    e->n_pegs++;
    return 1;
}

static int add_wall(snake_sim_env_t *e, const double v[5])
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

/* Exactly k comma-separated finite numbers in line, into v. */
static int parse_row(char *line, int k, double *v)
{
    char *p = line, *end;
    int i;
    for (i = 0; i < k; ++i) {
        errno = 0;
        v[i] = strtod(p, &end);
        if (end == p || errno != 0 || !isfinite(v[i])) return 0;
        while (*end == ' ' || *end == '\t') end++;
        if (i + 1 < k) {
            if (*end != ',') return 0;
            p = end + 1;
        } else {
            p = end;
        }
    }
    return *p == '\0';
}

static void chomp(char *s)
{
    size_t n = strlen(s);
    while (n > 0u && (s[n - 1] == '\n' || s[n - 1] == '\r' || s[n - 1] == ' ')) s[--n] = '\0';
}

/* One row of the file; 0 with the message in err on a bad one. */
static int file_row(snake_sim_env_t *e, const char *path, long ln, char *buf, int *section,
                    char *err, size_t errlen)
{
    double v[5];
    if (buf[0] == '\0' || buf[0] == '#') return 1;
    if (strcmp(buf, "x,y,r") == 0) {
        *section = 3;
        return 1;
    }
    if (strcmp(buf, "x0,y0,x1,y1,r") == 0) {
        *section = 5;
        return 1;
    }
    if (*section == 0) {
        snprintf(err, errlen,
                 "%s:%ld: expected the header line 'x,y,r' (or 'x0,y0,x1,y1,r'), got '%.60s'", path,
                 ln, buf);
        return 0;
    }
    if (!parse_row(buf, *section, v) || (*section == 3 ? v[2] : v[4]) < 0.0) {
        snprintf(err, errlen, "%s:%ld: expected %s with r >= 0, got '%.60s'", path, ln,
                 *section == 3 ? "3 numbers x,y,r" : "5 numbers x0,y0,x1,y1,r", buf);
        return 0;
    }
    if (*section == 3 ? !add_peg(e, v[0], v[1], v[2]) : !add_wall(e, v)) {
        snprintf(err, errlen, "%s:%ld: too many obstacles (at most %d pegs, %d walls)", path, ln,
                 SNAKE_SIM_MAX_PEGS, SNAKE_WORLD_MAX_WALLS);
        return 0;
    }
    return 1;
}

/* More lines than any obstacle file the program can hold (pegs and walls
 * are capped far below it). */
#define SNAKE_SIM_MAX_OBSTACLE_LINES 100000L

static snake_status_t load_file(snake_sim_env_t *e, const char *path, char *err, size_t errlen)
{
    char buf[512];
    long ln = 0;
    int section = 0;
    FILE *f = fopen(path, "r");
    if (f == NULL) {
        snprintf(err, errlen, "--obstacles: cannot read '%s': %s", path, strerror(errno));
        return SNAKE_E_IO;
    }
    while (fgets(buf, sizeof buf, f) != NULL) {
        ln++;
        /* a line with no end within the buffer (or with NUL bytes: /dev/zero),
         * or an endless file, is not an obstacle file */
        if ((strchr(buf, '\n') == NULL && !feof(f)) || ln > SNAKE_SIM_MAX_OBSTACLE_LINES) {
            snprintf(err, errlen, "%s:%ld: %s", path, ln,
                     ln > SNAKE_SIM_MAX_OBSTACLE_LINES ? "too many lines for an obstacle file"
                                                       : "line too long, or not text");
            fclose(f);
            return SNAKE_E_RANGE;
        }
        chomp(buf);
        if (!file_row(e, path, ln, buf, &section, err, errlen)) {
            fclose(f);
            return SNAKE_E_RANGE;
        }
    }
    fclose(f);
    if (section == 0) {
        snprintf(err, errlen, "%s:1: empty obstacle file (expected the header line 'x,y,r')", path);
        return SNAKE_E_RANGE;
    }
    return SNAKE_OK;
}

/* The staggered lattice of the default peg-field (env.h). */
static void lattice(snake_sim_env_t *e, double x0, double len, double body, double r_link)
{
    int i, j;
    for (i = 0; x0 + 0.5 * i <= x0 + len + 1e-9; ++i) {
        for (j = -5; j <= 5; ++j) {
            const double x = x0 + 0.5 * i, y = 0.45 * j + ((i & 1) ? 0.225 : 0.0);
            if (fabs(y) <= 2.0 + 1e-9 && !on_start_body(x, y, 0.05, body, r_link)) {
                (void)add_peg(e, x, y, 0.05);
            }
        }
    }
}

/* Random non-overlapping pegs (env.h): dart throwing. */
static void random_field(snake_sim_env_t *e, double x0, double len, double density, int seed,
                         double body, double r_link)
{
    const int want = (int)floor(density * len * 6.0 + 0.5);
    const int first = e->n_pegs;
    uint32_t s = 2463534242u ^ (uint32_t)seed * 2654435761u;
    long tries;
    if (s == 0u) s = 1u;
    for (tries = 0; e->n_pegs - first < want && tries < 200L * (want + 1); ++tries) {
        const double x = x0 + len * uniform(&s), y = -3.0 + 6.0 * uniform(&s);
        const double r = 0.03 + 0.04 * uniform(&s);
        int j, ok = !on_start_body(x, y, r, body, r_link);
        for (j = first; j < e->n_pegs && ok; ++j) {
            const double dx = e->pegs[j].x - x, dy = e->pegs[j].y - y, m = e->pegs[j].r + r + 0.02;
            ok = dx * dx + dy * dy >= m * m;
        }
        if (ok && !add_peg(e, x, y, r)) break;
    }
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
        if (o->seed >= 0)
            random_field(e, x0, len, o->density, o->seed, head, o->link_radius);
        else
            lattice(e, x0, len, head, o->link_radius);
        e->x_goal = head + o->field_length;
    } else if (o->scenario == SNAKE_SC_CORRIDOR) {
        const double y = 0.5 * o->corridor_width;
        const double a[5] = {-head - 30.0, y, head + 30.0, y, 0.0};
        const double b[5] = {-head - 30.0, -y, head + 30.0, -y, 0.0};
        (void)add_wall(e, a);
        (void)add_wall(e, b);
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
    e->pen = e->pen_max = e->energy = 0.0;
    e->rng = 0x9e3779b9u ^ (uint32_t)(o->seed + 1);
    st = build_scenario(e, o, err, errlen);
    if (st != SNAKE_OK) return st;
    if (o->obstacles != NULL) {
        st = load_file(e, o->obstacles, err, errlen);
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
                 "(%ld cells of 0.26 m, at most %d)",
                 need, SNAKE_SIM_MAX_CELLS);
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
        double f = e->truth[k].f, s = e->truth[k].s;
        if (o->contact_noise > 0.0) {
            f += o->contact_noise * gauss(&e->rng);
            s += 0.005 * gauss(&e->rng);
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

snake_status_t snake_sim_env_write(const snake_sim_env_t *e, const char *path, char *err,
                                   size_t errlen)
{
    sim_out_t out;
    FILE *f;
    int i;
    if (e == NULL || path == NULL || err == NULL || errlen == 0u) return SNAKE_E_NULL;
    if (sim_out_open(&out, path, err, errlen) != 0) return SNAKE_E_IO;
    f = out.f;
    fprintf(f, "x,y,r\n");
    for (i = 0; i < e->n_pegs; ++i)
        fprintf(f, "%.9g,%.9g,%.9g\n", e->pegs[i].x, e->pegs[i].y, e->pegs[i].r);
    if (e->n_walls > 0) fprintf(f, "x0,y0,x1,y1,r\n");
    for (i = 0; i < e->n_walls; ++i) {
        const snake_wall_t *w = &e->walls[i];
        fprintf(f, "%.9g,%.9g,%.9g,%.9g,%.9g\n", w->x0, w->y0, w->x1, w->y1, w->r);
    }
    (void)sim_out_check(&out);
    return sim_out_close(&out, err, errlen) == 0 ? SNAKE_OK : SNAKE_E_IO;
}
