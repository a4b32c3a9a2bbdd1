/* SPDX-License-Identifier: MIT
 * env_fields.c - the peg-field scenario's fields (env.h): the staggered
 * lattice, the random darts and the clustered darts. Each field is a pure
 * function of its seed: the held-out evaluation fields (docs/obstacles.md
 * section 6) are named by seed, so the generator below (xorshift32 and its
 * use) must not change.
 */
#include <math.h>
#include <stdint.h>

#include "env_internal.h"

static uint32_t xorshift(uint32_t *s)
{
    uint32_t x = *s;
    x ^= x << 13;
    x ^= x >> 17;
    x ^= x << 5;
    *s = x;
    return x;
}

double sim_env_uniform(uint32_t *s)
{
    return (double)(xorshift(s) >> 8) / 16777216.0;
}

double sim_env_gauss(uint32_t *s)
{
    double u1 = sim_env_uniform(s), u2 = sim_env_uniform(s);
    if (u1 < 1e-12) u1 = 1e-12;
    return sqrt(-2.0 * log(u1)) * cos(2.0 * 3.14159265358979323846 * u2);
}

/* The staggered lattice of the default peg-field (env.h). */
void sim_env_lattice(snake_sim_env_t *e, double x0, double len, double body, double r_link)
{
    int i, j;
    for (i = 0; x0 + 0.5 * i <= x0 + len + 1e-9; ++i) {
        for (j = -5; j <= 5; ++j) {
            const double x = x0 + 0.5 * i, y = 0.45 * j + ((i & 1) ? 0.225 : 0.0);
            if (fabs(y) <= 2.0 + 1e-9 && !sim_env_on_start_body(x, y, 0.05, body, r_link)) {
                (void)sim_env_add_peg(e, x, y, 0.05);
            }
        }
    }
}

/* Random non-overlapping pegs (env.h): dart throwing. */
void sim_env_random_field(snake_sim_env_t *e, double x0, double len, double density, int seed,
                          double body, double r_link)
{
    const int want = (int)floor(density * len * 6.0 + 0.5);
    const int first = e->n_pegs;
    uint32_t s = 2463534242u ^ (uint32_t)seed * 2654435761u;
    long tries;
    if (s == 0u) s = 1u;
    for (tries = 0; e->n_pegs - first < want && tries < 200L * (want + 1); ++tries) {
        const double x = x0 + len * sim_env_uniform(&s), y = -3.0 + 6.0 * sim_env_uniform(&s);
        const double r = 0.03 + 0.04 * sim_env_uniform(&s);
        int j, ok = !sim_env_on_start_body(x, y, r, body, r_link);
        for (j = first; j < e->n_pegs && ok; ++j) {
            const double dx = e->pegs[j].x - x, dy = e->pegs[j].y - y, m = e->pegs[j].r + r + 0.02;
            ok = dx * dx + dy * dy >= m * m;
        }
        if (ok && !sim_env_add_peg(e, x, y, r)) break;
    }
}

/* Clustered pegs (env.h): K = round(want / 4) cluster centres uniform over
 * the field, then dart throwing with each dart a Gaussian offset (sd 0.35 m
 * per axis) from a centre drawn uniformly; radii uniform in [0.035, 0.065],
 * no two pegs closer than 0.03 m surface to surface. */
void sim_env_clustered_field(snake_sim_env_t *e, double x0, double len, double density, int seed,
                             double body, double r_link)
{
    enum { MAX_CLUSTERS = SNAKE_SIM_MAX_RANDOM_PEGS / 4 + 1 };
    const int want = (int)floor(density * len * 6.0 + 0.5);
    const int first = e->n_pegs;
    int k = (int)floor(want / 4.0 + 0.5), i;
    double cx[MAX_CLUSTERS], cy[MAX_CLUSTERS];
    uint32_t s = 0x9e3779b9u ^ (uint32_t)seed * 2246822519u;
    long tries;
    if (s == 0u) s = 1u;
    if (k < 1) k = 1;
    if (k > MAX_CLUSTERS) k = MAX_CLUSTERS;
    for (i = 0; i < k; ++i) {
        cx[i] = x0 + len * sim_env_uniform(&s);
        cy[i] = -3.0 + 6.0 * sim_env_uniform(&s);
    }
    for (tries = 0; e->n_pegs - first < want && tries < 200L * (want + 1); ++tries) {
        const int c = (int)(sim_env_uniform(&s) * k);
        const double x = cx[c] + 0.35 * sim_env_gauss(&s), y = cy[c] + 0.35 * sim_env_gauss(&s);
        const double r = 0.035 + 0.03 * sim_env_uniform(&s);
        int j, ok = x >= x0 && x <= x0 + len && fabs(y) <= 3.0 &&
                    !sim_env_on_start_body(x, y, r, body, r_link);
        for (j = first; j < e->n_pegs && ok; ++j) {
            const double dx = e->pegs[j].x - x, dy = e->pegs[j].y - y, m = e->pegs[j].r + r + 0.03;
            ok = dx * dx + dy * dy >= m * m;
        }
        if (ok && !sim_env_add_peg(e, x, y, r)) break;
    }
}
