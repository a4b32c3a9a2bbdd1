/* SPDX-License-Identifier: MIT */
/* libFuzzer target (c): the joint controller (15), the reference clamp and
 * the serpenoid references.
 *
 * snake_jc_torques: a refused call leaves u untouched; an accepted one gives
 * finite torques within +-u_max that agree with the same law evaluated in
 * double precision (saturated), to float rounding. snake_clamp_refs and
 * snake_serpenoid_refs: refused -> untouched, accepted -> finite and within
 * the limit. */
#include <stdio.h>
#include "fuzz_util.h"
#include "snake/gait.h"
#include "snake/joint_ctrl.h"

static float pick(fz_t *f)
{
    return (fz_u8(f) & 3u) ? fz_range(f, -4.0f, 4.0f) : fz_float(f);
}

static void check_torques(fz_t *f)
{
    snake_jc_config_t c;
    float ref[SNAKE_MAX_JOINTS], ph[SNAKE_MAX_JOINTS], dph[SNAKE_MAX_JOINTS];
    float u[SNAKE_MAX_JOINTS], keep[SNAKE_MAX_JOINTS];
    const uint16_t n = (uint16_t)(fz_u8(f) % (SNAKE_MAX_JOINTS + 2u));
    uint16_t i;
    int st;
    c.kp = fz_float(f);
    c.kd = fz_float(f);
    c.u_max = fz_float(f);
    for (i = 0; i < SNAKE_MAX_JOINTS; ++i) {
        ref[i] = pick(f);
        ph[i] = pick(f);
        dph[i] = pick(f);
        u[i] = keep[i] = -999.0f;
    }
    st = snake_jc_torques(&c, n, ref, ph, dph, u);
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) {
        FZ_CHECK(memcmp(u, keep, sizeof u) == 0);
        return;
    }
    for (i = 0; i < n; ++i) {
        const double v =
            (double)c.kp * ((double)ref[i] - (double)ph[i]) - (double)c.kd * (double)dph[i];
        const double want =
            v > (double)c.u_max ? (double)c.u_max : (v < -(double)c.u_max ? -(double)c.u_max : v);
        const double tol =
            1e-5 * (fabs((double)c.kp * (double)ref[i]) + fabs((double)c.kp * (double)ph[i]) +
                    fabs((double)c.kd * (double)dph[i])) +
            1e-30;
        if (!(fz_finite(u[i]) && fabsf(u[i]) <= c.u_max))
            fprintf(stderr, "u=%g kp=%g kd=%g ref=%g phi=%g dphi=%g umax=%g\n", (double)u[i],
                    (double)c.kp, (double)c.kd, (double)ref[i], (double)ph[i], (double)dph[i],
                    (double)c.u_max);
        FZ_CHECK(fz_finite(u[i]) && fabsf(u[i]) <= c.u_max);
        if (fabs((double)u[i] - want) > tol) {
            fprintf(stderr, "u=%g want=%g kp=%g kd=%g ref=%g phi=%g dphi=%g umax=%g\n",
                    (double)u[i], want, (double)c.kp, (double)c.kd, (double)ref[i], (double)ph[i],
                    (double)dph[i], (double)c.u_max);
            abort();
        }
    }
    for (; i < SNAKE_MAX_JOINTS; ++i) FZ_CHECK(u[i] == -999.0f);
}

static void check_clamp(fz_t *f)
{
    float r[SNAKE_MAX_JOINTS], keep[SNAKE_MAX_JOINTS];
    const float lim = fz_float(f);
    const uint16_t n = (uint16_t)(fz_u8(f) % (SNAKE_MAX_JOINTS + 2u));
    uint16_t i;
    int st;
    for (i = 0; i < SNAKE_MAX_JOINTS; ++i) r[i] = keep[i] = pick(f);
    st = snake_clamp_refs(lim, n, r);
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) {
        FZ_CHECK(memcmp(r, keep, sizeof r) == 0);
        return;
    }
    for (i = 0; i < n; ++i) FZ_CHECK(fz_finite(r[i]) && fabsf(r[i]) <= lim);
}

static void check_serpenoid(fz_t *f)
{
    snake_serpenoid_t s, skeep;
    float r[SNAKE_MAX_JOINTS], keep[SNAKE_MAX_JOINTS];
    const uint16_t n = (uint16_t)(fz_u8(f) % (SNAKE_MAX_JOINTS + 2u));
    const float t = fz_float(f);
    uint16_t i;
    int st;
    memset(&s, 0x44, sizeof s);
    skeep = s;
    st = snake_serpenoid_init(&s, pick(f), pick(f), pick(f), pick(f), pick(f));
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) {
        FZ_CHECK(memcmp(&s, &skeep, sizeof s) == 0);
        return;
    }
    skeep = s;
    st = snake_serpenoid_set_offset(&s, pick(f));
    if (st != SNAKE_OK) FZ_CHECK(memcmp(&s, &skeep, sizeof s) == 0);
    for (i = 0; i < SNAKE_MAX_JOINTS; ++i) r[i] = keep[i] = 55.0f;
    st = snake_serpenoid_refs(&s, t, n, r);
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) {
        FZ_CHECK(memcmp(r, keep, sizeof r) == 0);
        return;
    }
    for (i = 0; i < n; ++i) FZ_CHECK(fz_finite(r[i]) && fabsf(r[i]) <= s.limit);
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_t f;
    int k = 0;
    f.p = data;
    f.n = size;
    while (f.n > 0 && k++ < 16) {
        const uint8_t op = fz_u8(&f);
        if (op % 3u == 0u)
            check_torques(&f);
        else if (op % 3u == 1u)
            check_clamp(&f);
        else
            check_serpenoid(&f);
    }
    return 0;
}
