/* SPDX-License-Identifier: MIT */
/* The body pose estimator (snake/env_pose.h): the shape from the joint
 * angles and the IMU yaw (link poses, yaw unwrapping), the translation from
 * the friction model (a straight body slowing down at mu_t g, a rigid arc
 * turning about its centre without slipping sideways, converging to it from
 * rest), the contacts (force, constraint, end cap), and the refusals (each one
 * changes nothing) and bounds (never NaN). */
#include <math.h>
#include <stddef.h>
#include <string.h>
#include "fw_test_util.h"
#include "snake/env_pose.h"

void setUp(void)
{
}
void tearDown(void)
{
}

#define NL 10u
#define L  0.1f

static snake_pose_t est, copy;
static snake_pose_config_t cfg;
static float phi[SNAKE_MAX_JOINTS], dphi[SNAKE_MAX_JOINTS];
static snake_pose_contact_t con[4];

static snake_pose_input_t input(float yaw, float yaw_rate)
{
    snake_pose_input_t in;
    in.phi = phi;
    in.dphi = dphi;
    in.n_joints = NL - 1u;
    in.yaw = yaw;
    in.yaw_rate = yaw_rate;
    in.dt = 0.01f;
    in.contacts = con;
    in.n_contacts = 0u;
    return in;
}

static void start(void)
{
    uint16_t i;
    for (i = 0; i < SNAKE_MAX_JOINTS; ++i) phi[i] = dphi[i] = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_config_default(&cfg, NL, L));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_init(&est, &cfg, 1.0f, -2.0f));
}

static void test_config_default_and_its_refusals(void)
{
    snake_pose_config_t c;
    memset(&c, 0x5a, sizeof c);
    copy.cfg = c;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_pose_config_default(NULL, NL, L));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_pose_config_default(&c, 1u, L));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_pose_config_default(&c, SNAKE_MAX_LINKS + 1u, L));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_pose_config_default(&c, NL, 0.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_pose_config_default(&c, NL, NAN));
    TEST_ASSERT_EQUAL_MEMORY(&copy.cfg, &c, sizeof c);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_config_default(&c, NL, L));
    TEST_ASSERT_EQUAL_UINT16(NL, c.n_links);
    TEST_ASSERT_EQUAL_FLOAT(0.1f, c.mu_t);
    TEST_ASSERT_EQUAL_FLOAT(1.0f, c.mu_n);
    TEST_ASSERT_EQUAL_FLOAT(9.81f, c.g);
}

static void test_init_refuses_each_bad_field_and_changes_nothing(void)
{
    snake_pose_config_t c;
    float *f[9];
    unsigned i;
    start();
    memcpy(&copy, &est, sizeof est);
    c = cfg;
    f[0] = &c.half_length;
    f[1] = &c.mass;
    f[2] = &c.g;
    f[3] = &c.mu_t;
    f[4] = &c.mu_n;
    f[5] = &c.eps;
    f[6] = &c.tol;
    f[7] = &c.contact_gain;
    f[8] = &c.end_cap;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_pose_init(NULL, &cfg, 0.0f, 0.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_pose_init(&est, NULL, 0.0f, 0.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_pose_init(&est, &cfg, INFINITY, 0.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_pose_init(&est, &cfg, 0.0f, -NAN));
    for (i = 0; i < 9u; ++i) {
        const float keep = *f[i];
        *f[i] = NAN;
        TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_pose_init(&est, &c, 0.0f, 0.0f));
        *f[i] = -1.0f;
        TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_pose_init(&est, &c, 0.0f, 0.0f));
        *f[i] = keep;
    }
    c.max_iter = 0u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_pose_init(&est, &c, 0.0f, 0.0f));
    c.max_iter = 8u;
    c.n_links = 1u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_pose_init(&est, &c, 0.0f, 0.0f));
    TEST_ASSERT_EQUAL_MEMORY(&copy, &est, sizeof est);
}

/* Link i's centre from the angles by the chain, about the centre of mass. */
static void expected(const float *th, float cx, float cy, float *ex, float *ey)
{
    float ax = 0.0f, ay = 0.0f, mx = 0.0f, my = 0.0f;
    uint16_t i;
    for (i = 0; i < NL; ++i) {
        if (i > 0u) {
            ax += L * (cosf(th[i - 1u]) + cosf(th[i]));
            ay += L * (sinf(th[i - 1u]) + sinf(th[i]));
        }
        ex[i] = ax;
        ey[i] = ay;
        mx += ax / (float)NL;
        my += ay / (float)NL;
    }
    for (i = 0; i < NL; ++i) {
        ex[i] += cx - mx;
        ey[i] += cy - my;
    }
}

static void test_straight_body_at_rest_stays_where_it_is(void)
{
    snake_pose_input_t in;
    uint16_t i, k;
    start();
    in = input(0.0f, 0.0f);
    for (k = 0; k < 100u; ++k) TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 1.0f, est.px);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, -2.0f, est.py);
    for (i = 0; i < NL; ++i) {
        TEST_ASSERT_FLOAT_WITHIN(1e-5f, 1.0f + (2.0f * (float)i - 9.0f) * L, est.x[i]);
        TEST_ASSERT_FLOAT_WITHIN(1e-6f, -2.0f, est.y[i]);
        TEST_ASSERT_EQUAL_FLOAT(0.0f, est.theta[i]);
    }
    TEST_ASSERT_EQUAL_UINT32(100u, est.updates);
}

static void test_bent_body_links_follow_the_joint_angles_and_the_head_yaw(void)
{
    snake_pose_input_t in;
    float th[NL], ex[NL], ey[NL], tb = 0.0f;
    uint16_t i;
    start();
    for (i = 0; i + 1u < NL; ++i) phi[i] = 0.3f * sinf(0.9f * (float)i);
    in = input(0.7f, 0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
    th[NL - 1u] = 0.7f;
    for (i = NL - 1u; i > 0u; --i) th[i - 1u] = th[i] + phi[i - 1u];
    for (i = 0; i < NL; ++i) tb += th[i] / (float)NL;
    expected(th, est.px, est.py, ex, ey);
    for (i = 0; i < NL; ++i) {
        TEST_ASSERT_FLOAT_WITHIN(1e-5f, th[i], est.theta[i]);
        TEST_ASSERT_FLOAT_WITHIN(1e-5f, ex[i], est.x[i]);
        TEST_ASSERT_FLOAT_WITHIN(1e-5f, ey[i], est.y[i]);
    }
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, tb, est.theta_bar);
}

static void test_yaw_is_unwrapped_across_pi(void)
{
    snake_pose_input_t in;
    start();
    in = input(3.1f, 0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
    in.yaw = -3.1f; /* 3.1832 rad, the nearest branch */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, 2.0f * PI_F - 3.1f, est.theta[NL - 1u]);
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, 2.0f * PI_F - 3.1f, est.theta_bar);
}

/* A straight body sliding along its axis with its joints still: Coulomb
 * friction mu_t m g per link slows it by mu_t g. */
static void test_sliding_straight_body_slows_down_at_mu_t_g(void)
{
    snake_pose_input_t in;
    start();
    est.vx = 0.5f;
    in = input(0.0f, 0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, 0.5f - 0.1f * 9.81f * 0.01f, est.vx);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.0f, est.vy);
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, 1.0f + 0.005f * (0.5f + est.vx), est.px);
}

/* A rigid arc (equal joint angles) turning about its centre at omega: every
 * link moves along its own axis, so with mu_t = 0 nothing slows it, and from
 * rest the normal friction brings it to that motion. */
static void arc(float *vx, float *vy, float th_head, float omega)
{
    float cx = 0.0f, cy = 0.0f, th = th_head, rad;
    uint16_t i;
    for (i = 0; i + 1u < NL; ++i) phi[i] = 0.1f;
    /* the chord of a link subtends 0.1 rad: radius l / sin(0.05) */
    rad = L / sinf(0.05f);
    for (i = NL; i-- > 0u;) { /* the link centres about the arc's centre, on its right */
        cx += rad * cosf(0.05f) * cosf(th + 0.5f * PI_F) / (float)NL;
        cy += rad * cosf(0.05f) * sinf(th + 0.5f * PI_F) / (float)NL;
        if (i > 0u) th += 0.1f;
    }
    *vx = -omega * cy; /* omega x (cm - centre) */
    *vy = omega * cx;
}

static void test_rigid_arc_turns_about_its_centre_without_slipping(void)
{
    snake_pose_input_t in;
    float vx, vy, th = 0.2f;
    uint16_t k;
    start();
    cfg.mu_t = 0.0f;
    cfg.max_iter = 20u; /* converged each update: the physics, not the cap */
    cfg.tol = 1e-6f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_init(&est, &cfg, 0.0f, 0.0f));
    arc(&vx, &vy, th, 0.5f);
    TEST_ASSERT_TRUE(fabsf(vx) + fabsf(vy) > 0.1f);
    in = input(th, 0.5f);
    for (k = 0; k < 100u; ++k) {
        in.yaw = th;
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
        th += 0.5f * 0.01f;
    }
    arc(&vx, &vy, th - 0.5f * 0.01f, 0.5f);
    TEST_ASSERT_FLOAT_WITHIN(1e-3f, vx, est.vx);
    TEST_ASSERT_FLOAT_WITHIN(1e-3f, vy, est.vy);
    TEST_ASSERT_EQUAL_UINT32(0u, est.not_converged);
}

static void test_sensed_force_pushes_the_body_away_from_the_obstacle(void)
{
    snake_pose_input_t in;
    start();
    cfg.contact_gain = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_init(&est, &cfg, 0.0f, 0.0f));
    in = input(0.0f, 0.0f);
    con[0].link = 5u;
    con[0].s = 0.0f;
    con[0].side = 1.0f; /* on the left: +y */
    con[0].force = 200.0f;
    in.n_contacts = 1u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
    TEST_ASSERT_TRUE(est.vy < -1e-3f);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.0f, est.vx);
}

static void test_contact_stops_the_link_moving_into_the_obstacle(void)
{
    snake_pose_input_t in;
    start();
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_init(&est, &cfg, 0.0f, 0.0f));
    est.vy = 0.2f; /* towards a peg on the left */
    in = input(0.0f, 0.0f);
    con[0].link = 3u;
    con[0].s = 0.05f;
    con[0].side = 1.0f;
    con[0].force = 10.0f;
    in.n_contacts = 1u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
    TEST_ASSERT_FLOAT_WITHIN(1e-2f, 0.0f, est.vy); /* 0.2 without it, less mu_n g dt */
    est.vy = -0.2f;                                /* away from it: free */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
    TEST_ASSERT_TRUE(est.vy < -0.05f);
}

/* On an end cap the side does not give the normal: the force is applied at
 * 45 deg between the link's normal and its axis (a peg behind the tail end,
 * on its left, pushes the body forward and to the right), at most the
 * ground's whole friction. */
static void test_end_cap_contact_pushes_at_45_degrees(void)
{
    snake_pose_input_t in;
    float vx;
    start();
    cfg.mu_t = cfg.mu_n = 0.2f;
    cfg.end_cap = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_init(&est, &cfg, 0.0f, 0.0f));
    in = input(0.0f, 0.0f);
    con[0].link = 1u;
    con[0].s = -L;
    con[0].side = 1.0f;
    con[0].force = 100.0f;
    in.n_contacts = 1u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
    TEST_ASSERT_TRUE(est.vx > 0.01f);
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, est.vx, -est.vy);
    /* with the cap (1: the ground's whole friction, 10 m g 0.2 = 19.62 N),
     * 100 N and 1000 N push alike, and less than 100 N uncapped */
    memcpy(&copy, &est, sizeof est);
    cfg.end_cap = 1.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_init(&est, &cfg, 0.0f, 0.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
    TEST_ASSERT_TRUE(est.vx < copy.vx - 0.01f);
    vx = est.vx;
    con[0].force = 1000.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_init(&est, &cfg, 0.0f, 0.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
    TEST_ASSERT_EQUAL_FLOAT(vx, est.vx);
    /* below the cap, 10 N pushes as without it */
    con[0].force = 10.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_init(&est, &cfg, 0.0f, 0.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
    vx = est.vx;
    TEST_ASSERT_TRUE(vx > 0.0f);
    cfg.end_cap = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_init(&est, &cfg, 0.0f, 0.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
    TEST_ASSERT_EQUAL_FLOAT(vx, est.vx);
}

static void test_update_refusals_change_nothing(void)
{
    snake_pose_input_t in, bad;
    start();
    phi[2] = 0.2f;
    in = input(0.3f, 0.1f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
    memcpy(&copy, &est, sizeof est);
    con[0].link = 2u;
    con[0].s = 0.0f;
    con[0].side = -1.0f;
    con[0].force = 1.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_pose_update(NULL, &in));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_pose_update(&est, NULL));
#define REFUSED(status, field, value)                             \
    bad = in;                                                     \
    bad.n_contacts = 1u;                                          \
    bad.field = value;                                            \
    TEST_ASSERT_EQUAL_INT(status, snake_pose_update(&est, &bad)); \
    TEST_ASSERT_EQUAL_MEMORY(&copy, &est, sizeof est)
    REFUSED(SNAKE_E_NULL, phi, NULL);
    REFUSED(SNAKE_E_NULL, dphi, NULL);
    REFUSED(SNAKE_E_NULL, contacts, NULL);
    REFUSED(SNAKE_E_RANGE, n_joints, NL);
    REFUSED(SNAKE_E_RANGE, dt, 0.0f);
    REFUSED(SNAKE_E_RANGE, dt, 1.5f);
    REFUSED(SNAKE_E_NONFINITE, dt, NAN);
    REFUSED(SNAKE_E_NONFINITE, yaw, INFINITY);
    REFUSED(SNAKE_E_RANGE, yaw, 2e4f);
    REFUSED(SNAKE_E_RANGE, yaw_rate, -2e3f);
    REFUSED(SNAKE_E_RANGE, n_contacts, SNAKE_POSE_MAX_CONTACTS + 1u);
    phi[4] = NAN;
    REFUSED(SNAKE_E_NONFINITE, yaw, 0.0f);
    phi[4] = 7.0f;
    REFUSED(SNAKE_E_RANGE, yaw, 0.0f);
    phi[4] = 0.0f;
    dphi[4] = 1e4f;
    REFUSED(SNAKE_E_RANGE, yaw, 0.0f);
    dphi[4] = 0.0f;
    con[0].link = 0u;
    REFUSED(SNAKE_E_RANGE, yaw, 0.0f);
    con[0].link = NL + 1u;
    REFUSED(SNAKE_E_RANGE, yaw, 0.0f);
    con[0].link = 2u;
    con[0].side = 0.5f;
    REFUSED(SNAKE_E_RANGE, yaw, 0.0f);
    con[0].side = 1.0f;
    con[0].s = 0.2f;
    REFUSED(SNAKE_E_RANGE, yaw, 0.0f);
    con[0].s = 0.0f;
    con[0].force = -1.0f;
    REFUSED(SNAKE_E_RANGE, yaw, 0.0f);
    con[0].force = NAN;
    REFUSED(SNAKE_E_NONFINITE, yaw, 0.0f);
    con[0].force = 1.0f;
#undef REFUSED
    bad = in;
    bad.n_contacts = 1u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &bad));
}

/* The extremes the bounds allow, for many updates: finite throughout. */
static void test_extreme_inputs_stay_finite(void)
{
    snake_pose_input_t in;
    uint16_t i;
    uint32_t k;
    start();
    in = input(1e4f, 1e3f);
    in.dt = 1.0f;
    for (i = 0; i < 4u; ++i) {
        con[i].link = (uint16_t)(1u + 3u * i);
        con[i].s = L;
        con[i].side = i % 2u ? 1.0f : -1.0f;
        con[i].force = 1e5f;
    }
    in.n_contacts = 4u;
    cfg.contact_gain = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_init(&est, &cfg, 0.0f, 0.0f));
    for (k = 0; k < 2000u; ++k) {
        for (i = 0; i + 1u < NL; ++i) {
            phi[i] = (k + i) % 2u ? 2.0f * PI_F : -2.0f * PI_F;
            dphi[i] = (k + i) % 3u ? 1e3f : -1e3f;
        }
        in.yaw = k % 2u ? 1e4f : -1e4f;
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
        if (k == 1000u) {
            cfg.contact_gain = 1e7f;
            cfg.eps = 1e-6f;
            cfg.mu_n = 10.0f;
            est.cfg = cfg;
        }
    }
    TEST_ASSERT_TRUE(isfinite(est.px) && isfinite(est.py) && isfinite(est.vx) && isfinite(est.vy) &&
                     isfinite(est.theta_bar));
    for (i = 0; i < NL; ++i) TEST_ASSERT_TRUE(isfinite(est.x[i]) && isfinite(est.y[i]));
}

/* The bounds of the defaults' arguments not refused above. */
static void test_config_default_refuses_the_remaining_bounds(void)
{
    snake_pose_config_t c;
    memset(&c, 0x5a, sizeof c);
    copy.cfg = c;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_pose_config_default(&c, NL, 10.5f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_pose_config_default(&c, NL, -0.1f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_pose_config_default(&c, NL, INFINITY));
    TEST_ASSERT_EQUAL_MEMORY(&copy.cfg, &c, sizeof c);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_config_default(&c, SNAKE_MAX_LINKS, 10.0f));
    TEST_ASSERT_EQUAL_UINT16(SNAKE_MAX_LINKS, c.n_links);
    TEST_ASSERT_EQUAL_FLOAT(1.0f, c.end_band);
}

/* One refused init: its status, and the state as it was. */
static void init_refused(snake_status_t status, const snake_pose_config_t *c)
{
    TEST_ASSERT_EQUAL_INT(status, snake_pose_init(&est, c, 0.0f, 0.0f));
    TEST_ASSERT_EQUAL_MEMORY(&copy, &est, sizeof est);
}

/* Each field above its upper bound, the three end-cap fields not finite,
 * and end_band below 0. */
static void test_init_refuses_each_upper_bound_and_changes_nothing(void)
{
    snake_pose_config_t c;
    float *f[12];
    const float above[12] = {10.5f, 1.5e3f, 101.0f, 10.5f, 10.5f, 1.5f,
                             1.5f,  1.5e7f, 0.2f,   1.5f,  1.5f,  101.0f};
    unsigned i;
    start();
    memcpy(&copy, &est, sizeof est);
    c = cfg;
    f[0] = &c.half_length;
    f[1] = &c.mass;
    f[2] = &c.g;
    f[3] = &c.mu_t;
    f[4] = &c.mu_n;
    f[5] = &c.eps;
    f[6] = &c.tol;
    f[7] = &c.contact_gain;
    f[8] = &c.end_band; /* above l = 0.1 */
    f[9] = &c.end_cos;
    f[10] = &c.end_sin;
    f[11] = &c.end_cap;
    for (i = 0; i < 12u; ++i) {
        const float keep = *f[i];
        *f[i] = above[i];
        init_refused(SNAKE_E_RANGE, &c);
        *f[i] = INFINITY;
        init_refused(SNAKE_E_NONFINITE, &c);
        *f[i] = keep;
    }
    c.end_cos = c.end_sin = -1.5f;
    init_refused(SNAKE_E_RANGE, &c);
    c.end_cos = c.end_sin = -1.0f; /* |.| <= 1: accepted below */
    c.end_band = -0.01f;
    init_refused(SNAKE_E_RANGE, &c);
    c.end_band = cfg.end_band;
    c.max_iter = 51u;
    init_refused(SNAKE_E_RANGE, &c);
    c.max_iter = 50u;
    c.n_links = SNAKE_MAX_LINKS + 1u;
    init_refused(SNAKE_E_RANGE, &c);
    c.n_links = SNAKE_MAX_LINKS;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_init(&est, &c, 0.0f, 0.0f));
    TEST_ASSERT_EQUAL_UINT16(SNAKE_MAX_LINKS, est.cfg.n_links);
}

/* The refusals of update not made above: each with its status, each
 * changing nothing; no contacts need no contact array. */
static void test_update_refuses_the_remaining_inputs(void)
{
    snake_pose_input_t in, bad;
    start();
    phi[1] = -0.4f;
    in = input(-0.3f, 0.2f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
    memcpy(&copy, &est, sizeof est);
    con[0].link = NL;
    con[0].s = -0.05f;
    con[0].side = 1.0f;
    con[0].force = 1.0f;
#define REFUSED(status, field, value)                             \
    bad = in;                                                     \
    bad.n_contacts = 1u;                                          \
    bad.field = value;                                            \
    TEST_ASSERT_EQUAL_INT(status, snake_pose_update(&est, &bad)); \
    TEST_ASSERT_EQUAL_MEMORY(&copy, &est, sizeof est)
    REFUSED(SNAKE_E_NONFINITE, yaw_rate, NAN);
    REFUSED(SNAKE_E_NONFINITE, dt, INFINITY);
    REFUSED(SNAKE_E_RANGE, dt, -0.01f);
    REFUSED(SNAKE_E_RANGE, yaw, -2e4f);
    REFUSED(SNAKE_E_RANGE, yaw_rate, 2e3f);
    REFUSED(SNAKE_E_RANGE, n_joints, NL - 2u);
    dphi[3] = INFINITY;
    REFUSED(SNAKE_E_NONFINITE, yaw, 0.0f);
    dphi[3] = -1.5e3f;
    REFUSED(SNAKE_E_RANGE, yaw, 0.0f);
    dphi[3] = 0.0f;
    phi[7] = -7.0f;
    REFUSED(SNAKE_E_RANGE, yaw, 0.0f);
    phi[7] = 0.0f;
    con[0].s = NAN;
    REFUSED(SNAKE_E_NONFINITE, yaw, 0.0f);
    con[0].s = -0.2f;
    REFUSED(SNAKE_E_RANGE, yaw, 0.0f);
    con[0].s = -0.05f;
    con[0].side = INFINITY;
    REFUSED(SNAKE_E_NONFINITE, yaw, 0.0f);
    con[0].side = -0.5f;
    REFUSED(SNAKE_E_RANGE, yaw, 0.0f);
    con[0].side = -1.0f;
    con[0].force = 2e5f;
    REFUSED(SNAKE_E_RANGE, yaw, 0.0f);
    con[0].force = INFINITY;
    REFUSED(SNAKE_E_NONFINITE, yaw, 0.0f);
    con[0].force = 1.0f;
#undef REFUSED
    bad = in;
    bad.contacts = NULL;
    bad.n_contacts = 0u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &bad));
    TEST_ASSERT_EQUAL_UINT32(2u, est.updates);
}

/* Across -pi the other way, and back: every link's angle moves on by the
 * small step, never by 2 pi. */
static void test_yaw_is_unwrapped_both_ways_over_many_turns(void)
{
    snake_pose_input_t in;
    float yaw = -3.0f, th = -3.0f;
    uint16_t k;
    start();
    in = input(yaw, 0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
    for (k = 0; k < 200u; ++k) { /* clockwise, about 4.8 turns */
        th -= 0.15f;
        yaw = th - 2.0f * PI_F * floorf((th + PI_F) / (2.0f * PI_F)); /* in [-pi, pi) */
        in.yaw = yaw;
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
        TEST_ASSERT_FLOAT_WITHIN(1e-3f, th, est.theta[NL - 1u]);
    }
    for (k = 0; k < 200u; ++k) { /* and back */
        th += 0.15f;
        in.yaw = th - 2.0f * PI_F * floorf((th + PI_F) / (2.0f * PI_F));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
        TEST_ASSERT_FLOAT_WITHIN(1e-3f, th, est.theta[NL - 1u]);
        TEST_ASSERT_FLOAT_WITHIN(1e-3f, th, est.theta[0]);
    }
    TEST_ASSERT_FLOAT_WITHIN(1e-3f, -3.0f, est.theta_bar);
}

/* The unit vectors of every quadrant of the head's angle: the tail's centre
 * lies 2 l (N - 1) behind the head's along (cos, sin) of the angle. */
static void test_link_centres_in_every_quadrant(void)
{
    const float yaw[8] = {0.3f, 1.9f, 3.5f, 5.0f, -0.3f, -1.9f, -3.5f, -5.0f};
    snake_pose_input_t in;
    unsigned k;
    for (k = 0; k < 8u; ++k) {
        start();
        in = input(yaw[k], 0.0f);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
        TEST_ASSERT_FLOAT_WITHIN(1e-5f, 18.0f * L * cosf(yaw[k]), est.x[NL - 1u] - est.x[0]);
        TEST_ASSERT_FLOAT_WITHIN(1e-5f, 18.0f * L * sinf(yaw[k]), est.y[NL - 1u] - est.y[0]);
    }
}

/* The Newton solver stops at max_iter evaluations: with one, V stays the
 * previous V and the update counts as not converged; with enough, the same
 * start converges. */
static void test_newton_solver_stops_at_its_evaluation_cap(void)
{
    snake_pose_input_t in;
    start();
    cfg.max_iter = 1u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_init(&est, &cfg, 0.0f, 0.0f));
    est.vx = 0.5f;
    in = input(0.0f, 0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
    TEST_ASSERT_EQUAL_FLOAT(0.5f, est.vx);
    TEST_ASSERT_EQUAL_UINT32(1u, est.not_converged);
    TEST_ASSERT_EQUAL_UINT32(1u, est.updates);
    cfg.max_iter = 20u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_init(&est, &cfg, 0.0f, 0.0f));
    est.vx = 0.5f;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, 0.5f - 0.1f * 9.81f * 0.01f, est.vx);
    TEST_ASSERT_EQUAL_UINT32(0u, est.not_converged);
}

/* With contact_gain > 0 a contact on an end cap pushes, one on a link's
 * side constrains: a peg ahead of the head (s = +l, on its right) pushes
 * the body back and to the left; the same contact on the link's side
 * (s = 0) ignores its force and only stops the motion towards it. */
static void test_side_constrains_and_end_cap_pushes_with_contact_gain(void)
{
    snake_pose_input_t in;
    float vx;
    start();
    cfg.mu_t = cfg.mu_n = 0.2f;
    cfg.end_cap = 0.0f; /* 100 N, above the ground's friction (19.62 N) */
    in = input(0.0f, 0.0f);
    con[0].link = NL;
    con[0].s = L;
    con[0].side = -1.0f;
    con[0].force = 100.0f;
    in.n_contacts = 1u;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_init(&est, &cfg, 0.0f, 0.0f));
    est.vx = 0.1f; /* towards the peg */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
    vx = est.vx;
    TEST_ASSERT_TRUE(vx < 0.1f - 0.2f * 9.81f * 0.01f - 1e-3f); /* more than friction */
    TEST_ASSERT_TRUE(est.vy > 1e-3f);
    con[0].s = 0.0f; /* on the side: only the normal is constrained */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_init(&est, &cfg, 0.0f, 0.0f));
    est.vx = 0.1f;
    est.vy = -0.1f; /* towards it (right) and along the link */
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
    TEST_ASSERT_FLOAT_WITHIN(1e-2f, 0.0f, est.vy);
    TEST_ASSERT_FLOAT_WITHIN(1e-3f, 0.1f - 0.2f * 9.81f * 0.01f, est.vx);
    TEST_ASSERT_TRUE(est.vx > vx);
}

/* A corrupted state (fields written by the caller, not by an update) whose
 * result would not be finite: refused with SNAKE_E_NONFINITE, the estimate
 * unchanged (only the scratch may differ). */
static void nonfinite_refused(void)
{
    snake_pose_input_t in = input(est.theta[NL - 1u], 0.0f);
    memcpy(&copy, &est, sizeof est);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_pose_update(&est, &in));
    TEST_ASSERT_EQUAL_MEMORY(&copy, &est, offsetof(snake_pose_t, work));
}

static void test_update_refuses_a_result_that_would_not_be_finite(void)
{
    snake_pose_input_t in;
    start();
    est.vx = NAN;
    nonfinite_refused();
    start();
    est.vy = NAN;
    nonfinite_refused();
    start();
    est.px = INFINITY;
    nonfinite_refused();
    start();
    est.py = -INFINITY;
    nonfinite_refused();
    /* finite centre of mass, the tail's centre beyond: the straight body
     * along +x has its tail at -9 l, along +y at -9 l in y */
    start();
    est.cfg.half_length = 1e37f;
    est.px = -3.4e38f;
    nonfinite_refused();
    start();
    in = input(0.5f * PI_F, 0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
    est.cfg.half_length = 1e37f;
    est.py = -3.4e38f;
    nonfinite_refused();
}

/* snake_pose_check: the update's checks alone. NULL refused; a
 * configuration corrupted behind the API (a zero mass, a NaN gain) refused
 * as SNAKE_E_RANGE; the input's refusals the same as the update's; nothing
 * changes, an accepted check included. */
static void test_check_refuses_null_and_a_corrupted_configuration(void)
{
    snake_pose_input_t in;
    start();
    in = input(0.2f, 0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
    memcpy(&copy, &est, sizeof est);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_check(&est, &in));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_pose_check(NULL, &in));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_pose_check(&est, NULL));
    in.dt = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_pose_check(&est, &in));
    in.dt = 0.01f;
    in.yaw = NAN;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_pose_check(&est, &in));
    in.yaw = 0.2f;
    TEST_ASSERT_EQUAL_MEMORY(&copy, &est, sizeof est);
    est.cfg.mass = 0.0f;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_pose_check(&est, &in));
    est.cfg.mass = copy.cfg.mass;
    est.cfg.contact_gain = NAN; /* NONFINITE in the configuration: still RANGE, "corrupted" */
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_pose_check(&est, &in));
    est.cfg.contact_gain = copy.cfg.contact_gain;
    TEST_ASSERT_EQUAL_MEMORY(&copy, &est, sizeof est);
}

/* A link count corrupted behind the API beyond SNAKE_MAX_LINKS (with a
 * joint count to match, so the input's check passes): the update indexed
 * its link arrays with it (UBSan: index 64 out of bounds); refused as
 * SNAKE_E_RANGE, as snake_pose_check refuses it, the estimate unchanged;
 * and a count of 1. */
static void test_update_refuses_a_corrupted_link_count(void)
{
    static float big_phi[2u * SNAKE_MAX_LINKS], big_dphi[2u * SNAKE_MAX_LINKS];
    snake_pose_input_t in;
    start();
    in = input(0.0f, 0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_pose_update(&est, &in));
    est.cfg.n_links = (uint16_t)(SNAKE_MAX_LINKS + 1u);
    in.phi = big_phi;
    in.dphi = big_dphi;
    in.n_joints = SNAKE_MAX_LINKS;
    memcpy(&copy, &est, sizeof est);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_pose_check(&est, &in));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_pose_update(&est, &in));
    TEST_ASSERT_EQUAL_MEMORY(&copy, &est, sizeof est);
    est.cfg.n_links = 1u; /* below the range: no joint */
    in.n_joints = 0u;
    memcpy(&copy, &est, sizeof est);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_pose_update(&est, &in));
    TEST_ASSERT_EQUAL_MEMORY(&copy, &est, sizeof est);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_config_default_and_its_refusals);
    RUN_TEST(test_init_refuses_each_bad_field_and_changes_nothing);
    RUN_TEST(test_straight_body_at_rest_stays_where_it_is);
    RUN_TEST(test_bent_body_links_follow_the_joint_angles_and_the_head_yaw);
    RUN_TEST(test_yaw_is_unwrapped_across_pi);
    RUN_TEST(test_sliding_straight_body_slows_down_at_mu_t_g);
    RUN_TEST(test_rigid_arc_turns_about_its_centre_without_slipping);
    RUN_TEST(test_sensed_force_pushes_the_body_away_from_the_obstacle);
    RUN_TEST(test_contact_stops_the_link_moving_into_the_obstacle);
    RUN_TEST(test_end_cap_contact_pushes_at_45_degrees);
    RUN_TEST(test_update_refusals_change_nothing);
    RUN_TEST(test_extreme_inputs_stay_finite);
    RUN_TEST(test_config_default_refuses_the_remaining_bounds);
    RUN_TEST(test_init_refuses_each_upper_bound_and_changes_nothing);
    RUN_TEST(test_update_refuses_the_remaining_inputs);
    RUN_TEST(test_yaw_is_unwrapped_both_ways_over_many_turns);
    RUN_TEST(test_link_centres_in_every_quadrant);
    RUN_TEST(test_newton_solver_stops_at_its_evaluation_cap);
    RUN_TEST(test_side_constrains_and_end_cap_pushes_with_contact_gain);
    RUN_TEST(test_update_refuses_a_result_that_would_not_be_finite);
    RUN_TEST(test_check_refuses_null_and_a_corrupted_configuration);
    RUN_TEST(test_update_refuses_a_corrupted_link_count);
    return UNITY_END();
}
