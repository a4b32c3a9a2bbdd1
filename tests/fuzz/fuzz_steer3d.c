/* SPDX-License-Identifier: MIT */
/* libFuzzer target: the steered 3-D rolling tick (steer3d.h): the heading
 * PI's output as the conical arc's cone, the arc's SCPs, the 3-D curve
 * deformation (snake_deform3_step).
 *
 * A session: a set-up (links, link length, the arc's angle and rate, the
 * PI's gains) and then ticks of (t, yaw, reference). Refused calls leave
 * their outputs as they were; an accepted PI step gives a finite |u| <=
 * u_max; accepted SCPs are finite with the middle SCP on the body axis;
 * accepted references are finite and within the joint limit. */
#include <stdio.h>
#include "fuzz_util.h"
#include "snake/motion3d.h"
#include "snake/steer3d.h"

static snake_hdg_pi_t pi;
static snake_cone3_t arc;
static snake_deform3_t dm;
static uint16_t n_links;
static float link_len;
static float yaw_ref[SNAKE_MAX_JOINTS], pitch_ref[SNAKE_MAX_JOINTS];

static int setup(fz_t *f)
{
    float cmax = 0.0f;
    int st;
    n_links = (uint16_t)(fz_u8(f) % (SNAKE_MAX_LINKS + 2u));
    link_len = fz_pick(f, 0.01f, 0.5f);
    (void)snake_cone3_default(&arc);
    arc.angle = fz_pick(f, 0.0f, 1.6f);
    arc.omega = fz_pick(f, -4.0f, 4.0f);
    st = snake_cone3_max(n_links, link_len, arc.angle, &cmax);
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) return 0;
    FZ_CHECK(fz_finite(cmax) && cmax > 0.0f && cmax <= 1.0f);
    st = snake_hdg_pi_init(&pi, fz_pick(f, 0.0f, 20.0f), fz_pick(f, 0.0f, 2.0f), cmax);
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) return 0;
    st = snake_deform3_init(&dm, n_links, link_len, (uint16_t)(n_links / 2u),
                            (float)(SNAKE_CONE3_SCPS / 2u), 0.5f * 3.14159265f);
    FZ_CHECK(st == SNAKE_OK);
    memset(yaw_ref, 0, sizeof yaw_ref);
    memset(pitch_ref, 0, sizeof pitch_ref);
    return 1;
}

static void tick(fz_t *f, uint8_t op)
{
    snake_hdg_pi_t pkeep;
    snake_scp3_t scps[SNAKE_CONE3_SCPS], skeep[SNAKE_CONE3_SCPS];
    float ykeep[SNAKE_MAX_JOINTS], pkeep_ref[SNAKE_MAX_JOINTS];
    const float t = fz_pick(f, 0.0f, 1000.0f), dt = fz_pick(f, 0.0f, 0.1f);
    const float yaw = fz_pick(f, -20.0f, 20.0f), ref = fz_pick(f, -4.0f, 4.0f);
    float u = -99.0f;
    uint16_t k;
    int st;
    (void)op; /* the one operation */
    memcpy(&pkeep, &pi, sizeof pi);
    st = snake_hdg_pi_step(&pi, dt, yaw, ref, &u);
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) {
        FZ_CHECK(memcmp(&pkeep, &pi, sizeof pi) == 0 && u == -99.0f);
        return;
    }
    FZ_CHECK(fz_finite(u) && fabsf(u) <= pi.u_max && fz_finite(pi.integral));
    arc.cone = u;
    memset(scps, 0x5A, sizeof scps);
    memcpy(skeep, scps, sizeof scps);
    st = snake_gait3_cone_scps(t, n_links, link_len, &arc, scps);
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) {
        FZ_CHECK(memcmp(skeep, scps, sizeof scps) == 0);
        return;
    }
    for (k = 0; k < SNAKE_CONE3_SCPS; ++k)
        FZ_CHECK(fz_finite(scps[k].p.x) && fz_finite(scps[k].p.y) && fz_finite(scps[k].p.z) &&
                 fz_finite(scps[k].alpha) && fz_finite(scps[k].beta));
    k = SNAKE_CONE3_SCPS / 2u;
    FZ_CHECK(scps[k].p.y == 0.0f && scps[k].p.z == 0.0f);
    memcpy(ykeep, yaw_ref, sizeof ykeep);
    memcpy(pkeep_ref, pitch_ref, sizeof pkeep_ref);
    st = snake_deform3_step(&dm, scps, SNAKE_CONE3_SCPS, yaw_ref, pitch_ref,
                            (uint16_t)(n_links - 1u));
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) {
        FZ_CHECK(memcmp(ykeep, yaw_ref, sizeof ykeep) == 0);
        FZ_CHECK(memcmp(pkeep_ref, pitch_ref, sizeof pkeep_ref) == 0);
        return;
    }
    for (k = 0; k + 1u < n_links; ++k)
        FZ_CHECK(fz_finite(yaw_ref[k]) && fabsf(yaw_ref[k]) <= 0.5f * 3.14159265f + 1e-6f &&
                 fz_finite(pitch_ref[k]) && fabsf(pitch_ref[k]) <= 0.5f * 3.14159265f + 1e-6f);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_drive(data, size, 200, 0xFF, setup, tick);
    return 0;
}
