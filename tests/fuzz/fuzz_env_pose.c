/* SPDX-License-Identifier: MIT */
/* libFuzzer target: the body pose estimator (snake/env_pose.h) driven by a
 * byte stream: snake_pose_init with a configuration from the stream (the
 * defaults with fuzzed fields, mostly valid), then updates with fuzzed
 * joint angles and rates, yaw, yaw rate, dt and contacts (mostly within
 * the documented bounds, edge values and raw bits sometimes), and now and
 * then a fresh init.
 *
 * Invariants checked on every call: it returns a known status; a refused
 * init changes nothing; a refused update changes nothing (the whole
 * snake_pose_t for a refusal of its inputs, everything but the scratch for
 * a non-finite result); an accepted update counts itself, and its estimate
 * (centre of mass, velocity, every link's centre and angle, theta_bar) is
 * finite. */
#include <stddef.h>
#include <stdio.h>
#include "fuzz_util.h"
#include "snake/env_pose.h"

static snake_pose_t est, keep;
static float phi[SNAKE_MAX_JOINTS], dphi[SNAKE_MAX_JOINTS];
static snake_pose_contact_t con[SNAKE_POSE_MAX_CONTACTS + 1u];

static float pick(fz_t *f, float lo, float hi)
{
    return (fz_u8(f) & 15u) ? fz_range(f, lo, hi) : fz_float(f);
}

static int setup(fz_t *f)
{
    snake_pose_config_t c;
    const uint16_t n = (uint16_t)(2u + fz_u8(f) % (SNAKE_MAX_LINKS - 1u));
    const uint8_t which = fz_u8(f);
    int st;
    if (snake_pose_config_default(&c, n, 0.1f) != SNAKE_OK) return 0;
    if (which & 1u) c.mu_t = pick(f, 0.0f, 2.0f);
    if (which & 2u) c.mu_n = pick(f, 0.0f, 2.0f);
    if (which & 4u) c.eps = pick(f, 1e-6f, 0.1f);
    if (which & 8u) c.contact_gain = pick(f, 0.0f, 1e6f);
    if (which & 16u) c.max_iter = (uint16_t)(fz_u8(f) % 60u);
    if (which & 32u) c.tol = pick(f, 1e-9f, 1e-2f);
    if (which & 64u) c.end_band = pick(f, 0.0f, 0.1f);
    if (which & 128u) c.mass = pick(f, 1e-3f, 10.0f);
    if (which & 192u) c.end_cap = pick(f, 0.0f, 5.0f);
    memcpy(&keep, &est, sizeof est);
    st = snake_pose_init(&est, &c, pick(f, -10.0f, 10.0f), pick(f, -10.0f, 10.0f));
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) FZ_CHECK(memcmp(&keep, &est, sizeof est) == 0);
    return st == SNAKE_OK;
}

static void update(fz_t *f, uint8_t op)
{
    const uint16_t n = est.cfg.n_links;
    snake_pose_input_t in;
    uint16_t i, nc;
    int st;
    (void)op; /* the one operation */
    for (i = 0; i + 1u < n; ++i) {
        phi[i] = pick(f, -1.5f, 1.5f);
        dphi[i] = pick(f, -5.0f, 5.0f);
    }
    nc = (uint16_t)(fz_u8(f) % 6u);
    if (nc == 5u) nc = (uint16_t)(SNAKE_POSE_MAX_CONTACTS + (fz_u8(f) & 1u));
    for (i = 0; i < nc; ++i) {
        const uint8_t b = fz_u8(f);
        con[i].link = (uint16_t)(b & 0x80u ? fz_u8(f) : 1u + b % n);
        con[i].s = pick(f, -est.cfg.half_length, est.cfg.half_length);
        con[i].side = b & 0x40u ? pick(f, -1.0f, 1.0f) : (b & 1u ? 1.0f : -1.0f);
        con[i].force = pick(f, 0.0f, 200.0f);
    }
    in.phi = phi;
    in.dphi = dphi;
    in.n_joints = (uint16_t)(n - 1u + ((fz_u8(f) & 31u) == 0u));
    in.yaw = pick(f, -4.0f, 4.0f);
    in.yaw_rate = pick(f, -3.0f, 3.0f);
    in.dt = pick(f, 1e-3f, 0.05f);
    in.contacts = con;
    in.n_contacts = nc;
    memcpy(&keep, &est, sizeof est);
    st = snake_pose_update(&est, &in);
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) {
        FZ_CHECK(memcmp(&keep, &est, offsetof(snake_pose_t, work)) == 0);
        FZ_CHECK(st == SNAKE_E_NONFINITE || memcmp(&keep, &est, sizeof est) == 0);
        return;
    }
    FZ_CHECK(est.updates == keep.updates + 1u);
    FZ_CHECK(fz_finite(est.px) && fz_finite(est.py) && fz_finite(est.vx) && fz_finite(est.vy));
    FZ_CHECK(fz_finite(est.theta_bar));
    for (i = 0; i < n; ++i) {
        FZ_CHECK(fz_finite(est.x[i]) && fz_finite(est.y[i]) && fz_finite(est.theta[i]));
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_drive(data, size, 300, 0xFF, setup, update);
    return 0;
}
