/* SPDX-License-Identifier: MIT */
/* libFuzzer target: the decentralized contact reflex (snake/reflex.h)
 * driven by a byte stream: snake_rfx_init with a configuration from the
 * stream (the defaults with fuzzed fields, mostly valid), then steps with
 * fuzzed joint angles, contacts (force, side, position), heading and joint
 * count (mostly within the documented bounds, edge values and raw bits
 * sometimes), and now and then a fresh init.
 *
 * Invariants checked on every call: it returns a known status; a refused
 * init or step changes nothing (the whole snake_rfx_t, and the references);
 * an accepted step gives N - 1 finite references within +-joint_limit. */
#include <stddef.h>
#include <stdio.h>
#include "fuzz_util.h"
#include "snake/reflex.h"

static snake_rfx_t rfx, keep;
static float phi[SNAKE_MAX_JOINTS], ref[SNAKE_MAX_JOINTS], ref_keep[SNAKE_MAX_JOINTS];
static float force[SNAKE_MAX_LINKS], side[SNAKE_MAX_LINKS], pos[SNAKE_MAX_LINKS];

static int setup(fz_t *f)
{
    snake_rfx_config_t c;
    const uint16_t n = (uint16_t)(2u + fz_u8(f) % (SNAKE_MAX_LINKS - 1u));
    const uint16_t which = fz_u16(f);
    int st;
    if (snake_rfx_config_default(&c, n, 0.2f, 0.01f) != SNAKE_OK) return 0;
    if (which & 1u) c.amp = fz_pick(f, 0.0f, 1.5f);
    if (which & 2u) c.omega = fz_pick(f, 0.0f, 100.0f);
    if (which & 4u) c.v = fz_pick(f, 0.01f, 10.0f);
    if (which & 8u) c.follow = fz_pick(f, 0.0f, 1.0f);
    if (which & 16u) c.gain = fz_pick(f, -1.0f, 1.0f);
    if (which & 32u) c.f_sat = fz_pick(f, 1e-3f, 100.0f);
    if (which & 64u) c.tau_f = fz_pick(f, 0.0f, 10.0f);
    if (which & 128u) c.k_heading = fz_pick(f, 0.0f, 10.0f);
    if (which & 256u) c.max_offset = fz_pick(f, 0.0f, 1.5f);
    if (which & 512u) c.joint_limit = fz_pick(f, 0.01f, 3.14f);
    if (which & 1024u) c.dt = fz_pick(f, 1e-4f, 1.0f);
    if (which & 2048u) c.link = fz_pick(f, 1e-3f, 10.0f);
    if (which & 4096u) c.n_links = (uint16_t)fz_u8(f);
    memcpy(&keep, &rfx, sizeof rfx);
    st = snake_rfx_init(&rfx, &c);
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) FZ_CHECK(memcmp(&keep, &rfx, sizeof rfx) == 0);
    return st == SNAKE_OK;
}

static void step(fz_t *f, uint8_t op)
{
    const uint16_t n = rfx.cfg.n_links;
    const float l = 0.5f * rfx.cfg.link;
    const uint8_t mode = fz_u8(f);
    snake_rfx_sense_t in;
    uint16_t i, nj;
    int st;
    (void)op; /* the one operation */
    for (i = 0; i + 1u < n; ++i) phi[i] = fz_pick(f, -1.6f, 1.6f);
    for (i = 0; i < n; ++i) {
        const uint8_t b = fz_u8(f);
        force[i] = (b & 3u) == 0u ? 0.0f : fz_pick(f, 0.0f, 200.0f);
        side[i] = (b & 0x40u) ? fz_pick(f, -1.0f, 1.0f) : (b & 4u ? 1.0f : (b & 8u ? -1.0f : 0.0f));
        pos[i] = fz_pick(f, -l, l);
    }
    in.phi = phi;
    in.force = (mode & 1u) ? NULL : force;
    in.side = (mode & 2u) ? NULL : side;
    in.pos = (mode & 4u) ? NULL : pos;
    in.theta_bar = fz_pick(f, -4.0f, 4.0f);
    in.theta_ref = fz_pick(f, -4.0f, 4.0f);
    nj = (uint16_t)(n - 1u + ((mode & 0xF0u) == 0u));
    memcpy(&keep, &rfx, sizeof rfx);
    memcpy(ref_keep, ref, sizeof ref);
    st = snake_rfx_step(&rfx, &in, ref, nj);
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) {
        FZ_CHECK(memcmp(&keep, &rfx, sizeof rfx) == 0);
        FZ_CHECK(memcmp(ref_keep, ref, sizeof ref) == 0);
        return;
    }
    for (i = 0; i + 1u < n; ++i) {
        FZ_CHECK(fz_finite(ref[i]) && fabsf(ref[i]) <= rfx.cfg.joint_limit);
        FZ_CHECK(fz_finite(rfx.rfx[i]));
    }
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_drive(data, size, 300, 0xFF, setup, step);
    return 0;
}
