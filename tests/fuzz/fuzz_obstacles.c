/* SPDX-License-Identifier: MIT
 * fuzz_obstacles.c - libFuzzer target for snakesim's obstacle-file reader
 * (host_sim/snakesim/env_obstacles.c, --obstacles FILE) and the world it builds
 * (host_sim/model/world.h). The input's first byte picks the scenario (low
 * two bits: none, none, peg-field, corridor) and the robot's links (2 + the
 * next four bits); the rest is the file, written to an in-memory file
 * (memfd_create: a regular file, opened by the reader through
 * /proc/self/fd/N, with no disk write per input) and read by
 * snake_sim_env_setup.
 *
 * Invariants checked (abort() on a violation, so libFuzzer keeps the input):
 * - the status is SNAKE_OK, SNAKE_E_RANGE or SNAKE_E_IO;
 * - a refusal has a non-empty one-line message;
 * - an accepted world: every obstacle finite and within the documented
 *   bounds (|x|, |y| <= SNAKE_WORLD_MAX_COORD, radii in [0,
 *   SNAKE_WORLD_MAX_RADIUS]), at most the capacities, none within 2 cm of
 *   the robot's start body; the model's world built exactly when there are
 *   obstacles; the far side finite;
 * - no contact at the start state (the start body is clear), and finite
 *   contact forces and summaries with the robot moved onto the first
 *   obstacle, every penetration within the pair's reach.
 *
 *   make fuzz FUZZ_SECONDS=300     (mk/70-fuzz.mk)
 */
#define _GNU_SOURCE /* memfd_create */
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <unistd.h>

#include "env.h"
#include "options.h"
#include "scenario.h"

static char path[64];
static int mem_fd = -1;

static void check(int ok)
{
    if (!ok) abort();
}

int LLVMFuzzerInitialize(int *argc, char ***argv)
{
    (void)argc;
    (void)argv;
    mem_fd = memfd_create("fuzz_obstacles", 0u);
    check(mem_fd >= 0);
    snprintf(path, sizeof path, "/proc/self/fd/%d", mem_fd);
    return 0;
}

/* The file's contents: the bytes, nothing more. */
static void write_file(const uint8_t *p, size_t n)
{
    size_t done = 0u;
    check(ftruncate(mem_fd, 0) == 0);
    while (done < n) {
        const ssize_t k = pwrite(mem_fd, p + done, n - done, (off_t)done);
        check(k > 0);
        done += (size_t)k;
    }
}

static int one_line(const char *err, size_t len)
{
    size_t i;
    for (i = 0; i < len && err[i] != '\0'; ++i) {
        if ((unsigned char)err[i] < 0x20u || err[i] == 0x7f) return 0;
    }
    return i > 0u && i < len;
}

static int coord_ok(double v)
{
    return isfinite(v) && fabs(v) <= SNAKE_WORLD_MAX_COORD;
}

static int radius_ok(double r)
{
    return isfinite(r) && r >= 0.0 && r <= SNAKE_WORLD_MAX_RADIUS;
}

/* Squared distance from (px, py) to the segment a-b. */
static double seg_d2(double ax, double ay, double bx, double by, double px, double py)
{
    const double ex = bx - ax, ey = by - ay, e2 = ex * ex + ey * ey;
    double u = e2 > 0.0 ? ((px - ax) * ex + (py - ay) * ey) / e2 : 0.0;
    u = fmax(0.0, fmin(1.0, u));
    return (ax + u * ex - px) * (ax + u * ex - px) + (ay + u * ey - py) * (ay + u * ey - py);
}

/* 1 if the segment a-b (radius r) keeps 2 cm clear of the start body
 * (|x| <= body, y = 0, radius r_link). */
static int clear_of_body(double ax, double ay, double bx, double by, double r, double body,
                         double r_link)
{
    const double m = r + r_link + 0.02;
    double d2;
    if ((ay <= 0.0) != (by <= 0.0) && fabs(ax + (bx - ax) * (-ay / (by - ay))) <= body) return 0;
    d2 = fmin(seg_d2(-body, 0.0, body, 0.0, ax, ay), seg_d2(-body, 0.0, body, 0.0, bx, by));
    d2 = fmin(d2, fmin(seg_d2(ax, ay, bx, by, -body, 0.0), seg_d2(ax, ay, bx, by, body, 0.0)));
    return d2 >= m * m * (1.0 - 1e-12);
}

static void check_world(const snake_sim_env_t *e, const snake_sim_opts_t *o)
{
    const double body = o->links * o->half_length;
    int i;
    check(e->n_pegs >= 0 && e->n_pegs <= SNAKE_SIM_MAX_PEGS);
    check(e->n_walls >= 0 && e->n_walls <= SNAKE_WORLD_MAX_WALLS);
    for (i = 0; i < e->n_pegs; ++i) {
        const snake_peg_t *q = &e->pegs[i];
        check(coord_ok(q->x) && coord_ok(q->y) && radius_ok(q->r));
        check(clear_of_body(q->x, q->y, q->x, q->y, q->r, body, o->link_radius));
    }
    for (i = 0; i < e->n_walls; ++i) {
        const snake_wall_t *w = &e->walls[i];
        check(coord_ok(w->x0) && coord_ok(w->y0) && coord_ok(w->x1) && coord_ok(w->y1) &&
              radius_ok(w->r));
        check(clear_of_body(w->x0, w->y0, w->x1, w->y1, w->r, body, o->link_radius));
    }
    check(e->has_world == (e->n_pegs + e->n_walls > 0));
    check((snake_sim_env_world(e) != NULL) == e->has_world);
    if (e->has_world) check(isfinite(e->x_goal));
}

/* The contacts at state x: finite, each penetration within its reach. */
static double contacts(const snake_model_params_t *p, const snake_world_t *w, const double *x)
{
    snake_link_contact_t out[SNAKE_SIM_MAX_LINKS];
    double fx[SNAKE_SIM_MAX_LINKS], fy[SNAKE_SIM_MAX_LINKS], tau[SNAKE_SIM_MAX_LINKS];
    double energy = -1.0, depth = -1.0;
    const double reach = w->cp.r_link + SNAKE_WORLD_MAX_RADIUS;
    int k;
    check(snake_model_contacts(p, w, x, out, &energy, &depth) == SNAKE_OK);
    check(snake_model_contact_forces(p, w, x, fx, fy, tau) == SNAKE_OK);
    check(isfinite(energy) && energy >= 0.0 && depth >= 0.0 && depth <= reach);
    for (k = 0; k < p->n; ++k) {
        check(isfinite(fx[k]) && isfinite(fy[k]) && isfinite(tau[k]));
        check(out[k].n >= 0 && isfinite(out[k].f) && out[k].f >= 0.0);
        check(out[k].depth >= 0.0 && out[k].depth <= reach && fabs(out[k].s) <= p->l);
    }
    return depth;
}

static void check_contacts(const snake_sim_env_t *e, const snake_sim_opts_t *o)
{
    static double x[SNAKE_SIM_MAX_STATE];
    snake_model_params_t p;
    const snake_world_t *w = snake_sim_env_world(e);
    if (w == NULL) return;
    check(snake_sim_model_params(o, &p) == SNAKE_OK);
    memset(x, 0, sizeof x);
    check(contacts(&p, w, x) == 0.0); /* the start body is clear */
    if (e->n_pegs > 0) {
        x[p.n] = e->pegs[0].x;
        x[p.n + 1] = e->pegs[0].y;
    } else {
        x[p.n] = e->walls[0].x0;
        x[p.n + 1] = e->walls[0].y0;
    }
    x[2 * p.n + 2] = 0.3; /* moving, for the damping and friction terms */
    (void)contacts(&p, w, x);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    static snake_sim_env_t env;
    static const snake_sim_scenario_t sc[4] = {SNAKE_SC_UNDULATION, SNAKE_SC_UNDULATION,
                                               SNAKE_SC_PEG_FIELD, SNAKE_SC_CORRIDOR};
    snake_sim_opts_t o;
    char err[512];
    snake_status_t st;
    const uint8_t head = size > 0u ? data[0] : 0u;
    check(snake_sim_opts_default(&o, sc[head & 3u]) == SNAKE_OK);
    o.links = 2 + ((head >> 2) & 15);
    o.obstacles = path;
    write_file(data + 1, size > 1u ? size - 1u : 0u);
    memset(err, 0, sizeof err);
    st = snake_sim_env_setup(&env, &o, err, sizeof err);
    check(st == SNAKE_OK || st == SNAKE_E_RANGE || st == SNAKE_E_IO);
    if (st != SNAKE_OK) {
        check(one_line(err, sizeof err));
        return 0;
    }
    check_world(&env, &o);
    check_contacts(&env, &o);
    return 0;
}
