/* SPDX-License-Identifier: MIT */
/* libFuzzer target (b): the curve, virtual-snake and motion-generator API
 * driven by a byte stream of operations.
 *
 * Invariants checked on every call: it returns a known status; an OK
 * result is finite (points, parameters, references) and references lie
 * within the joint limit; a refused call changes nothing (memcmp of the
 * whole state and of the outputs before and after). */
#include <stdio.h>
#include "fuzz_util.h"
#include "snake/curve.h"
#include "snake/gait.h"
#include "snake/motion.h"
#include "snake/vsnake.h"

static snake_mg_t mg, mg_keep;
static snake_curve_t cv, cv_keep;
static snake_deform_t df, df_keep;
static snake_vsnake_t vs, vs_keep;
static float phi[SNAKE_MAX_JOINTS], phi_keep[SNAKE_MAX_JOINTS];

static void refs_ok(const float *r, uint16_t n, float limit)
{
    uint16_t i;
    for (i = 0; i < n; ++i) FZ_CHECK(fz_finite(r[i]) && fabsf(r[i]) <= limit);
}

static snake_scp_t read_scp(fz_t *f)
{
    snake_scp_t s;
    s.p.x = fz_float(f);
    s.p.y = fz_float(f);
    s.psi = fz_float(f);
    s.alpha = fz_float(f);
    return s;
}

/* A small gait from the stream: sometimes a built-in, sometimes user-made. */
static int make_gait(fz_t *f, snake_gait_t *g)
{
    const uint8_t which = fz_u8(f);
    const float scale = (which & 0x10u) ? fz_float(f) : fz_range(f, 0.01f, 1.0f);
    if ((which & 3u) == 0u) return snake_gait_lateral_undulation(g, scale);
    if ((which & 3u) == 1u) return snake_gait_concertina(g, scale);
    {
        float dx[SNAKE_GAIT_MAX_SCPS], dy[SNAKE_GAIT_MAX_SCPS], al[SNAKE_GAIT_MAX_SCPS];
        const uint16_t n = (uint16_t)(fz_u8(f) % (SNAKE_GAIT_MAX_SCPS + 2u));
        uint16_t k;
        for (k = 0; k < SNAKE_GAIT_MAX_SCPS; ++k) {
            dx[k] = fz_range(f, -0.5f, 2.0f);
            dy[k] = fz_range(f, -2.0f, 2.0f);
            al[k] = fz_range(f, -1.6f, 1.6f);
        }
        if (which & 0x20u) dx[0] = fz_float(f);
        return snake_gait_init(g, n, dx, dy, al, scale);
    }
}

static void op_mg_step(fz_t *f)
{
    const float dt = (fz_u8(f) & 1u) ? fz_float(f) : fz_range(f, 0.0f, 0.05f);
    const float tb = (fz_u8(f) & 1u) ? fz_float(f) : fz_range(f, -4.0f, 4.0f);
    const float tr = fz_range(f, -4.0f, 4.0f);
    uint16_t nj = (uint16_t)(mg.cfg.n_links - 1u);
    int st;
    if ((fz_u8(f) & 0x0Fu) == 0u) nj = (uint16_t)(nj + 1u);
    memcpy(&mg_keep, &mg, sizeof mg);
    memcpy(phi_keep, phi, sizeof phi);
    st = snake_mg_step(&mg, dt, tb, tr, phi, nj);
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) {
        FZ_CHECK(memcmp(&mg_keep, &mg, sizeof mg) == 0);
        FZ_CHECK(memcmp(phi_keep, phi, sizeof phi) == 0);
        return;
    }
    refs_ok(phi, nj, mg.cfg.joint_limit);
    FZ_CHECK(fz_finite(mg.s_head) && mg.s_head >= 0.0f &&
             mg.s_head <= snake_curve_s_max(&mg.curve));
    {
        snake_bezier_t seg;
        snake_vec2_t o;
        uint32_t n = 0;
        FZ_CHECK(snake_mg_segments_appended(&mg, &n) == SNAKE_OK);
        if (n > 0 && snake_mg_segment(&mg, n - 1u, &seg, &o) == SNAKE_OK) {
            FZ_CHECK(fz_finite(seg.p0.x) && fz_finite(seg.p1.y) && fz_finite(seg.p2.x));
            FZ_CHECK(fz_finite(o.x) && fz_finite(o.y));
        }
    }
}

static void op_curve(fz_t *f, uint8_t op)
{
    int st;
    memcpy(&cv_keep, &cv, sizeof cv);
    if (op == 0u) {
        snake_scp_t s = read_scp(f);
        st = snake_curve_append(&cv, &s);
    } else if (op == 1u) {
        st = snake_curve_drop(&cv, fz_u8(f));
    } else if (op == 2u) {
        st = snake_curve_recentre(&cv, (fz_u8(f) & 1u) ? fz_float(f) : (float)(int8_t)fz_u8(f),
                                  (float)(int8_t)fz_u8(f));
    } else {
        snake_vec2_t p = {12345.0f, 12345.0f};
        const float s = (fz_u8(f) & 1u) ? fz_float(f) : fz_range(f, 0.0f, snake_curve_s_max(&cv));
        st = (op == 3u) ? snake_curve_eval(&cv, s, &p) : snake_curve_deriv(&cv, s, &p);
        FZ_CHECK(fz_status_known(st));
        if (st == SNAKE_OK)
            FZ_CHECK(fz_finite(p.x) && fz_finite(p.y));
        else
            FZ_CHECK(p.x == 12345.0f && p.y == 12345.0f);
        FZ_CHECK(memcmp(&cv_keep, &cv, sizeof cv) == 0);
        return;
    }
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) FZ_CHECK(memcmp(&cv_keep, &cv, sizeof cv) == 0);
}

static void op_align(fz_t *f)
{
    const uint16_t n = (uint16_t)(2u + fz_u8(f) % (SNAKE_MAX_LINKS + 1u));
    const float L = (fz_u8(f) & 1u) ? fz_float(f) : fz_range(f, 0.01f, 1.0f);
    const float s = (fz_u8(f) & 1u) ? fz_float(f) : fz_range(f, 0.0f, snake_curve_s_max(&cv));
    int st;
    uint16_t k;
    memcpy(&vs_keep, &vs, sizeof vs);
    memcpy(&cv_keep, &cv, sizeof cv);
    st = snake_vsnake_align_head(&cv, n, L, s, &vs);
    FZ_CHECK(fz_status_known(st));
    FZ_CHECK(memcmp(&cv_keep, &cv, sizeof cv) == 0);
    if (st == SNAKE_OK) {
        FZ_CHECK(vs.n_links == n);
        for (k = 0; k <= n; ++k) FZ_CHECK(fz_finite(vs.point[k].x) && fz_finite(vs.point[k].y));
        for (k = 0; k + 1u < n; ++k) FZ_CHECK(fz_finite(vs.phi[k]));
    } else if (st != SNAKE_E_NONFINITE) {
        FZ_CHECK(memcmp(&vs_keep, &vs, sizeof vs) == 0);
    }
}

static void op_deform(fz_t *f)
{
    snake_scp_t scps[8];
    const uint16_t k = (uint16_t)(fz_u8(f) % 9u);
    uint16_t i;
    int st;
    scps[0].p.x = 0.0f;
    scps[0].p.y = 0.0f;
    scps[0].psi = 0.0f;
    scps[0].alpha = fz_range(f, -1.0f, 1.0f);
    for (i = 1; i < 8; ++i) {
        scps[i] = scps[i - 1];
        scps[i].p.x += fz_range(f, 0.0f, 1.0f);
        scps[i].p.y += fz_range(f, -1.0f, 1.0f);
        scps[i].alpha = fz_range(f, -1.5f, 1.5f);
    }
    if (fz_u8(f) & 1u) scps[fz_u8(f) % 8u] = read_scp(f);
    memcpy(&df_keep, &df, sizeof df);
    memcpy(phi_keep, phi, sizeof phi);
    st = snake_deform_step(&df, scps, k, phi, (uint16_t)(df.n_links - 1u));
    FZ_CHECK(fz_status_known(st));
    if (st == SNAKE_OK) {
        refs_ok(phi, (uint16_t)(df.n_links - 1u), df.joint_limit);
    } else {
        FZ_CHECK(memcmp(&df_keep, &df, sizeof df) == 0);
        FZ_CHECK(memcmp(phi_keep, phi, sizeof phi) == 0);
    }
}

static void op_bezier(fz_t *f)
{
    snake_bezier_t b;
    snake_vec2_t v = {777.0f, 777.0f};
    float a = 777.0f;
    const float s0 = (fz_u8(f) & 1u) ? fz_float(f) : fz_range(f, 0.0f, 1.0f);
    const float s1 = fz_range(f, 0.0f, 1.0f);
    int st;
    b.p0.x = fz_float(f);
    b.p0.y = fz_float(f);
    b.p1.x = fz_float(f);
    b.p1.y = fz_float(f);
    b.p2.x = fz_float(f);
    b.p2.y = fz_float(f);
    st = snake_bezier_eval(&b, s0, &v);
    FZ_CHECK(fz_status_known(st));
    FZ_CHECK(st == SNAKE_OK ? (fz_finite(v.x) && fz_finite(v.y)) : (v.x == 777.0f));
    v.x = 777.0f;
    st = snake_bezier_deriv(&b, s0, &v);
    FZ_CHECK(st == SNAKE_OK ? (fz_finite(v.x) && fz_finite(v.y)) : (v.x == 777.0f));
    st = snake_bezier_tangent_angle(&b, s0, &a);
    FZ_CHECK(st == SNAKE_OK ? (fz_finite(a) && fabsf(a) <= 3.1416f) : (a == 777.0f));
    a = 777.0f;
    st = snake_bezier_arc_length(&b, s0, s1, &a);
    FZ_CHECK(st == SNAKE_OK ? (fz_finite(a) && a >= 0.0f) : (a == 777.0f));
}

static void op_rolling(fz_t *f)
{
    snake_scp_t r[3], keep[3];
    const float t = fz_float(f);
    const uint16_t n = fz_u8(f);
    const float L = fz_float(f);
    int st, k;
    memset(r, 0x33, sizeof r);
    memcpy(keep, r, sizeof r);
    st = snake_gait_rolling_scps(t, n, L, r);
    FZ_CHECK(fz_status_known(st));
    if (st != SNAKE_OK) {
        FZ_CHECK(memcmp(keep, r, sizeof r) == 0);
        return;
    }
    for (k = 0; k < 3; ++k) FZ_CHECK(snake_scp_check(&r[k]) == SNAKE_OK);
}

static int setup(fz_t *f)
{
    snake_mg_config_t cfg;
    snake_gait_t g;
    const uint16_t n = (uint16_t)(2u + fz_u8(f) % (SNAKE_MAX_LINKS - 1u));
    const float L = fz_range(f, 0.02f, 0.5f);
    const uint8_t flags = fz_u8(f);
    /* cleared, padding included: the state is byte-compared after refusals */
    memset(&cfg, 0, sizeof cfg);
    memset(&g, 0, sizeof g);
    memset(&mg, 0, sizeof mg);
    memset(&df, 0, sizeof df);
    memset(&vs, 0, sizeof vs);
    memset(phi, 0, sizeof phi);
    if (snake_mg_config_default(&cfg, n, L) != SNAKE_OK) return 0;
    cfg.start_mode = SNAKE_START_PAPER; /* the corpus was grown on the paper's start */
    if (flags & 1u) cfg.v_shape = fz_float(f);
    if (flags & 2u) cfg.k_theta = fz_float(f);
    if (flags & 4u) cfg.dir_mode = SNAKE_DIR_ABSOLUTE;
    if (flags & 8u) cfg.joint_limit = fz_range(f, 0.0f, 3.2f);
    if (flags & 16u) cfg.link_length = fz_float(f);
    if (make_gait(f, &g) != SNAKE_OK) return 0;
    if (snake_mg_init(&mg, &cfg, &g) != SNAKE_OK) return 0;
    (void)snake_curve_init(&cv);
    if (snake_deform_init(&df, n, L, (uint16_t)(fz_u8(f) % (n + 1u)), fz_range(f, 0.0f, 2.0f),
                          fz_range(f, 0.1f, 3.14f)) != SNAKE_OK) {
        (void)snake_deform_init(&df, n, L, 0u, 0.0f, 1.0f);
    }
    return 1;
}

/* A burst of normal ticks, then one fuzzed. */
static void op_burst(fz_t *f)
{
    const unsigned burst = fz_u8(f);
    unsigned k;
    for (k = 0; k < burst; ++k) {
        const uint16_t nj = (uint16_t)(mg.cfg.n_links - 1u);
        const int st = snake_mg_step(&mg, 0.01f, 0.0f, 0.0f, phi, nj);
        FZ_CHECK(st == SNAKE_OK || st == SNAKE_E_RANGE); /* RANGE: a tick too long for the ring */
        if (st == SNAKE_OK) refs_ok(phi, nj, mg.cfg.joint_limit);
    }
    op_mg_step(f);
}

/* One operation, chosen by its byte op. */
static void op_any(fz_t *f, uint8_t op)
{
    switch (op % 12u) {
    case 0:
    case 1:
    case 2:
    case 3: op_burst(f); break;
    case 4:
    case 5:
    case 6:
    case 7:
    case 8: op_curve(f, (uint8_t)(op % 12u - 4u)); break;
    case 9: op_align(f); break;
    case 10: op_deform(f); break;
    default:
        if (op & 0x80u)
            op_rolling(f);
        else
            op_bezier(f);
        break;
    }
}

/* No re-setup byte: 0xFF is a burst, as before the driver was shared. */
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    fz_drive(data, size, 400, FZ_NO_RESETUP, setup, op_any);
    return 0;
}
