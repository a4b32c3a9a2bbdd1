/* SPDX-License-Identifier: MIT */
/* The decentralized contact reflex (snake/reflex.h): the head's wave and
 * its heading offset, the propagation tail-ward by exactly tau = 2 l / v
 * (the references, or the measured angles), the reflex's sign, weights,
 * saturation and low-pass, the joint limit, and the refusals (each one
 * changes nothing) and bounds (never NaN). */
#include <math.h>
#include <stddef.h>
#include <string.h>
#include "fw_test_util.h"
#include "snake/reflex.h"

void setUp(void)
{
}
void tearDown(void)
{
}

#define NL   10u
#define NJ   (NL - 1u)
#define LINK 0.2f
#define DT   0.01f
#define DEGF (3.14159265f / 180.0f)

static snake_rfx_t rfx, copy;
static snake_rfx_config_t cfg;
static float phi[SNAKE_MAX_JOINTS], out[SNAKE_MAX_JOINTS];
static float force[SNAKE_MAX_LINKS], side[SNAKE_MAX_LINKS], pos[SNAKE_MAX_LINKS];

static snake_rfx_sense_t sense(int contacts)
{
    snake_rfx_sense_t in;
    in.phi = phi;
    in.force = contacts ? force : NULL;
    in.side = contacts ? side : NULL;
    in.pos = contacts ? pos : NULL;
    in.theta_bar = 0.0f;
    in.theta_ref = 0.0f;
    return in;
}

/* The default robot: no heading gain, no reflex, unless a test sets them. */
static void start(float gain, float k_heading)
{
    TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_config_default(&cfg, NL, LINK, DT));
    cfg.gain = gain;
    cfg.k_heading = k_heading;
    TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_init(&rfx, &cfg));
    memset(phi, 0, sizeof phi);
    memset(force, 0, sizeof force);
    memset(side, 0, sizeof side);
    memset(pos, 0, sizeof pos);
}

static void step_ok(int contacts)
{
    snake_rfx_sense_t in = sense(contacts);
    TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_step(&rfx, &in, out, NJ));
}

void test_config_default_and_its_refusals(void)
{
    snake_rfx_config_t c;
    memset(&c, 0x5a, sizeof c);
    copy.cfg = c;
    TEST_ASSERT_EQUAL(SNAKE_E_NULL, snake_rfx_config_default(NULL, NL, LINK, DT));
    TEST_ASSERT_EQUAL(SNAKE_E_RANGE, snake_rfx_config_default(&c, 1u, LINK, DT));
    TEST_ASSERT_EQUAL(SNAKE_E_RANGE, snake_rfx_config_default(&c, SNAKE_MAX_LINKS + 1u, LINK, DT));
    TEST_ASSERT_EQUAL(SNAKE_E_RANGE, snake_rfx_config_default(&c, NL, 0.0f, DT));
    TEST_ASSERT_EQUAL(SNAKE_E_RANGE, snake_rfx_config_default(&c, NL, LINK, 2.0f));
    TEST_ASSERT_EQUAL(SNAKE_E_NONFINITE, snake_rfx_config_default(&c, NL, NAN, DT));
    TEST_ASSERT_EQUAL(SNAKE_E_NONFINITE, snake_rfx_config_default(&c, NL, LINK, INFINITY));
    TEST_ASSERT_EQUAL_MEMORY(&copy.cfg, &c, sizeof c);
    TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_config_default(&c, NL, LINK, DT));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 60.0f * DEGF, c.amp);
    TEST_ASSERT_EQUAL_FLOAT(-0.6f, c.gain);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 70.0f * DEGF, c.omega);
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, 0.35f, c.v); /* 40 deg between joints */
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 90.0f * DEGF, c.joint_limit);
}

/* Each field just outside its range (or NaN) is refused; r stays as it was. */
void test_init_refuses_each_bad_field_and_changes_nothing(void)
{
    static const struct {
        size_t off;
        float bad;
        snake_status_t st;
    } rows[] = {
        {offsetof(snake_rfx_config_t, link), 0.0f, SNAKE_E_RANGE},
        {offsetof(snake_rfx_config_t, link), 10.5f, SNAKE_E_RANGE},
        {offsetof(snake_rfx_config_t, dt), 0.0f, SNAKE_E_RANGE},
        {offsetof(snake_rfx_config_t, amp), -0.1f, SNAKE_E_RANGE},
        {offsetof(snake_rfx_config_t, amp), 1.6f, SNAKE_E_RANGE},
        {offsetof(snake_rfx_config_t, omega), 101.0f, SNAKE_E_RANGE},
        {offsetof(snake_rfx_config_t, v), 0.0f, SNAKE_E_RANGE},
        {offsetof(snake_rfx_config_t, follow), 1.5f, SNAKE_E_RANGE},
        {offsetof(snake_rfx_config_t, gain), -1.5f, SNAKE_E_RANGE},
        {offsetof(snake_rfx_config_t, f_sat), 0.0f, SNAKE_E_RANGE},
        {offsetof(snake_rfx_config_t, tau_f), -1.0f, SNAKE_E_RANGE},
        {offsetof(snake_rfx_config_t, k_heading), 11.0f, SNAKE_E_RANGE},
        {offsetof(snake_rfx_config_t, max_offset), 2.0f, SNAKE_E_RANGE},
        {offsetof(snake_rfx_config_t, joint_limit), 0.0f, SNAKE_E_RANGE},
        {offsetof(snake_rfx_config_t, joint_limit), 0.4f, SNAKE_E_RANGE}, /* < amp */
        {offsetof(snake_rfx_config_t, joint_limit), 3.5f, SNAKE_E_RANGE},
        {offsetof(snake_rfx_config_t, omega), NAN, SNAKE_E_NONFINITE},
        {offsetof(snake_rfx_config_t, gain), INFINITY, SNAKE_E_NONFINITE},
    };
    size_t i;
    start(0.3f, 0.5f);
    step_ok(0);
    copy = rfx;
    for (i = 0; i < sizeof rows / sizeof rows[0]; ++i) {
        snake_rfx_config_t c = cfg;
        memcpy((char *)&c + rows[i].off, &rows[i].bad, sizeof(float));
        TEST_ASSERT_EQUAL_MESSAGE(rows[i].st, snake_rfx_init(&rfx, &c), "row");
        TEST_ASSERT_EQUAL_MEMORY(&copy, &rfx, sizeof rfx);
    }
    {
        snake_rfx_config_t c = cfg;
        c.n_links = 1u;
        TEST_ASSERT_EQUAL(SNAKE_E_RANGE, snake_rfx_init(&rfx, &c));
        c.n_links = SNAKE_MAX_LINKS + 1u;
        TEST_ASSERT_EQUAL(SNAKE_E_RANGE, snake_rfx_init(&rfx, &c));
    }
    TEST_ASSERT_EQUAL(SNAKE_E_NULL, snake_rfx_init(NULL, &cfg));
    TEST_ASSERT_EQUAL(SNAKE_E_NULL, snake_rfx_init(&rfx, NULL));
    TEST_ASSERT_EQUAL_MEMORY(&copy, &rfx, sizeof rfx);
}

/* The head joint follows amp sin(omega t) from t = dt on. */
void test_head_joint_is_the_sine_wave(void)
{
    int k;
    start(0.0f, 0.0f);
    for (k = 1; k <= 300; ++k) {
        step_ok(0);
        TEST_ASSERT_FLOAT_WITHIN(1e-4f, cfg.amp * sinf(cfg.omega * DT * (float)k), out[NJ - 1u]);
    }
}

/* With follow 0, joint j is joint j + 1 delayed by tau = 2 l / v: at v =
 * 0.2 m/s, tau = 1 s = 100 ticks, so joint j at tick k is the head at tick
 * k - (N - 2 - j) 100 (sampling every ceil(100 / 14) = 8 ticks and
 * interpolating: exact to the interpolation of a sine, within 1e-3). */
void test_the_wave_travels_tail_ward_by_tau_per_joint(void)
{
    static float head[2000];
    int k, j;
    start(0.0f, 0.0f);
    cfg.v = 0.2f;
    cfg.amp = 30.0f * DEGF;
    TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_init(&rfx, &cfg));
    for (k = 1; k < 2000; ++k) {
        step_ok(0);
        head[k] = out[NJ - 1u];
        for (j = 0; j < (int)NJ - 1; ++j) {
            const int lag = ((int)NJ - 1 - j) * 100;
            if (k < lag + 20) continue; /* the wave has not arrived (the start is a ramp) */
            /* linear interpolation of a sine every 8 ticks: <= 6e-4 per joint */
            TEST_ASSERT_FLOAT_WITHIN(7e-4f * (float)(lag / 100), head[k - lag], out[j]);
        }
    }
}

/* follow 1: what travels is the measured angle of the head-ward joint. */
void test_follow_one_propagates_the_measured_angles(void)
{
    int k;
    start(0.0f, 0.0f);
    cfg.follow = 1.0f;
    cfg.amp = 0.0f;
    cfg.v = 0.2f; /* tau 100 ticks */
    TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_init(&rfx, &cfg));
    phi[5] = 0.4f; /* joint 6 held bent by the world */
    for (k = 1; k <= 400; ++k) {
        step_ok(0);
        if (k <= 93) TEST_ASSERT_EQUAL_FLOAT(0.0f, out[4]); /* the samples of tick <= -7 */
        if (k > 110) TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.4f, out[4]);
        if (k > 210) TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.0f, out[3]); /* phi[4] measured 0 */
    }
    TEST_ASSERT_EQUAL_FLOAT(0.0f, out[6]); /* head-ward of the bend: untouched */
}

/* Heading: theta_ref left of theta_bar gives a negative (leftward) head
 * offset -k (theta_ref - theta_bar), clamped to max_offset, wrapped. */
void test_heading_offset_sign_clamp_and_wrap(void)
{
    snake_rfx_sense_t in;
    start(0.0f, 0.5f);
    cfg.amp = 0.0f;
    TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_init(&rfx, &cfg));
    in = sense(0);
    in.theta_ref = 0.2f;
    TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_step(&rfx, &in, out, NJ));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, -0.1f, out[NJ - 1u]);
    in.theta_ref = 3.0f;
    TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_step(&rfx, &in, out, NJ));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, -cfg.max_offset, out[NJ - 1u]);
    in.theta_ref = 3.0f;
    in.theta_bar = -3.0f; /* 6 rad apart = -0.283 rad wrapped */
    TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_step(&rfx, &in, out, NJ));
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, 0.5f * (6.2831853f - 6.0f), out[NJ - 1u]);
}

/* A peg on the left of link 4 at its centre: joints 3 and 4 (array 2, 3)
 * bend left (phi < 0) by gain / 2 each at full force once the low-pass has
 * settled; half the force gives half; a peg at the head end loads joint 4
 * only; the right side mirrors it. */
void test_reflex_wraps_the_obstacle_with_its_weights(void)
{
    int k;
    start(0.4f, 0.0f);
    cfg.amp = 0.0f;
    cfg.v = 0.01f; /* the wave does not reach the next joint within the test */
    TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_init(&rfx, &cfg));
    force[3] = 50.0f;
    side[3] = 1.0f;
    for (k = 0; k < 200; ++k) step_ok(1);
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, -0.2f, out[2]);
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, -0.2f, out[3]);
    TEST_ASSERT_EQUAL_FLOAT(0.0f, out[1]);
    TEST_ASSERT_EQUAL_FLOAT(0.0f, out[4]);
    force[3] = 0.5f * cfg.f_sat;
    side[3] = -1.0f;
    pos[3] = 0.1f; /* the head end of the link */
    for (k = 0; k < 200; ++k) step_ok(1);
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, 0.0f, out[2]);
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, 0.2f, out[3]);
}

/* tau_f: after one time constant the reflex term is at 1 - 1/e of its
 * target (to the discretisation's 2 %). */
void test_reflex_low_pass(void)
{
    int k;
    start(0.4f, 0.0f);
    cfg.amp = 0.0f;
    cfg.v = 0.01f;
    cfg.tau_f = 0.5f;
    TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_init(&rfx, &cfg));
    force[0] = 100.0f; /* the tail link: only its head joint exists */
    side[0] = 1.0f;
    for (k = 0; k < 50; ++k) step_ok(1);
    TEST_ASSERT_FLOAT_WITHIN(0.02f * 0.2f, -0.2f * (1.0f - expf(-1.0f)), out[0]);
}

/* Whatever the input, the references stay within the joint limit. */
void test_joint_limit_holds_under_full_reflex(void)
{
    int k, j;
    start(1.0f, 10.0f);
    cfg.joint_limit = 0.6f;
    cfg.amp = 0.6f;
    cfg.follow = 1.0f;
    TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_init(&rfx, &cfg));
    for (j = 0; j < (int)NL; ++j) {
        force[j] = 1e4f;
        side[j] = 1.0f;
    }
    for (j = 0; j < (int)NJ; ++j) phi[j] = -3.0e38f;
    for (k = 0; k < 500; ++k) {
        snake_rfx_sense_t in = sense(1);
        in.theta_ref = 3.0f;
        TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_step(&rfx, &in, out, NJ));
        for (j = 0; j < (int)NJ; ++j) {
            TEST_ASSERT_TRUE(isfinite(out[j]));
            TEST_ASSERT_TRUE(fabsf(out[j]) <= 0.6f);
        }
    }
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, -0.6f, out[0]);
}

/* Every refusal of a step leaves phi_ref and the controller as they were. */
void test_step_refusals_change_nothing(void)
{
    snake_rfx_sense_t in;
    int k;
    start(0.3f, 0.5f);
    for (k = 0; k < 37; ++k) step_ok(1);
    copy = rfx;
    for (k = 0; k < (int)NJ; ++k) out[k] = 7.0f;
    in = sense(1);
    TEST_ASSERT_EQUAL(SNAKE_E_NULL, snake_rfx_step(NULL, &in, out, NJ));
    TEST_ASSERT_EQUAL(SNAKE_E_NULL, snake_rfx_step(&rfx, NULL, out, NJ));
    TEST_ASSERT_EQUAL(SNAKE_E_NULL, snake_rfx_step(&rfx, &in, NULL, NJ));
    TEST_ASSERT_EQUAL(SNAKE_E_RANGE, snake_rfx_step(&rfx, &in, out, NJ - 1u));
    in.phi = NULL;
    TEST_ASSERT_EQUAL(SNAKE_E_NULL, snake_rfx_step(&rfx, &in, out, NJ));
    in = sense(1);
    in.side = NULL;
    TEST_ASSERT_EQUAL(SNAKE_E_NULL, snake_rfx_step(&rfx, &in, out, NJ));
    in = sense(1);
    in.theta_bar = NAN;
    TEST_ASSERT_EQUAL(SNAKE_E_NONFINITE, snake_rfx_step(&rfx, &in, out, NJ));
    in = sense(1);
    phi[3] = INFINITY;
    TEST_ASSERT_EQUAL(SNAKE_E_NONFINITE, snake_rfx_step(&rfx, &in, out, NJ));
    phi[3] = 0.0f;
    force[2] = -1.0f;
    TEST_ASSERT_EQUAL(SNAKE_E_RANGE, snake_rfx_step(&rfx, &in, out, NJ));
    force[2] = NAN;
    TEST_ASSERT_EQUAL(SNAKE_E_NONFINITE, snake_rfx_step(&rfx, &in, out, NJ));
    force[2] = 1.0f;
    side[2] = 0.5f;
    TEST_ASSERT_EQUAL(SNAKE_E_RANGE, snake_rfx_step(&rfx, &in, out, NJ));
    side[2] = 1.0f;
    pos[2] = 0.102f; /* beyond 1.01 l */
    TEST_ASSERT_EQUAL(SNAKE_E_RANGE, snake_rfx_step(&rfx, &in, out, NJ));
    TEST_ASSERT_EQUAL_MEMORY(&copy, &rfx, sizeof rfx);
    for (k = 0; k < (int)NJ; ++k) TEST_ASSERT_EQUAL_FLOAT(7.0f, out[k]);
    pos[2] = 0.1005f; /* within 1.01 l: clamped to l, accepted */
    TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_step(&rfx, &in, out, NJ));
}

/* The longest delay (v 0.01 m/s, 10 m links, dt 1e-4: 10^7 ticks) and the
 * shortest (one tick or less) keep the line consistent and finite. */
void test_delay_extremes(void)
{
    int k;
    start(0.0f, 0.0f);
    cfg.link = 10.0f;
    cfg.v = 0.01f;
    cfg.dt = 1e-4f;
    TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_init(&rfx, &cfg));
    TEST_ASSERT_TRUE(rfx.every >= 71428u);
    for (k = 0; k < 100; ++k) step_ok(0);
    TEST_ASSERT_EQUAL_FLOAT(0.0f, out[0]);
    start(0.0f, 0.0f);
    cfg.link = 0.001f;
    cfg.v = 10.0f;
    cfg.amp = 30.0f * DEGF;
    TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_init(&rfx, &cfg));
    TEST_ASSERT_EQUAL_UINT32(1u, rfx.every);
    for (k = 0; k < 50; ++k) {
        step_ok(0);
        /* a delay of 1e-2 ticks per joint: joint 0 is the head of this tick
         * but for 8 x 1 % of one tick's change (6.4e-3 rad) */
        TEST_ASSERT_FLOAT_WITHIN(1e-3f, out[NJ - 1u], out[0]);
    }
}

/* The speed of the defaults is link omega / (40 deg), held within [0.01,
 * 10] m/s: a 1-mm link would give 1.75 mm/s, a 10-m link 17.5 m/s. */
void test_config_default_clamps_the_speed(void)
{
    snake_rfx_config_t c;
    TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_config_default(&c, NL, 0.001f, DT));
    TEST_ASSERT_EQUAL_FLOAT(0.01f, c.v);
    TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_init(&rfx, &c));
    TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_config_default(&c, NL, 10.0f, DT));
    TEST_ASSERT_EQUAL_FLOAT(10.0f, c.v);
    TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_init(&rfx, &c));
    TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_config_default(&c, NL, 5.0f, DT));
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, 8.75f, c.v); /* inside: not clamped */
}

/* The refusals of the sensed contacts not covered above: a NaN side or
 * position, an infinite heading reference; each changes nothing. */
void test_step_refuses_a_nonfinite_side_position_or_reference(void)
{
    snake_rfx_sense_t in;
    int k;
    start(0.3f, 0.5f);
    for (k = 0; k < 5; ++k) step_ok(1);
    copy = rfx;
    for (k = 0; k < (int)NJ; ++k) out[k] = 7.0f;
    in = sense(1);
    in.theta_ref = INFINITY;
    TEST_ASSERT_EQUAL(SNAKE_E_NONFINITE, snake_rfx_step(&rfx, &in, out, NJ));
    in = sense(1);
    side[6] = NAN;
    TEST_ASSERT_EQUAL(SNAKE_E_NONFINITE, snake_rfx_step(&rfx, &in, out, NJ));
    side[6] = 0.0f;
    pos[6] = -INFINITY;
    TEST_ASSERT_EQUAL(SNAKE_E_NONFINITE, snake_rfx_step(&rfx, &in, out, NJ));
    pos[6] = 0.0f;
    TEST_ASSERT_EQUAL_MEMORY(&copy, &rfx, sizeof rfx);
    for (k = 0; k < (int)NJ; ++k) TEST_ASSERT_EQUAL_FLOAT(7.0f, out[k]);
}

/* pos NULL with force and side given: every contact at its link's centre,
 * so the two joints get gain / 2 each, the same as pos 0 given. */
void test_no_positions_put_each_contact_at_its_link_s_centre(void)
{
    static snake_rfx_t with_pos;
    static float out_pos[SNAKE_MAX_JOINTS];
    snake_rfx_sense_t in;
    int k;
    start(0.4f, 0.0f);
    cfg.amp = 0.0f;
    cfg.v = 0.01f;
    TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_init(&rfx, &cfg));
    with_pos = rfx;
    force[5] = 50.0f;
    side[5] = -1.0f;
    for (k = 0; k < 200; ++k) {
        in = sense(1);
        in.pos = NULL;
        TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_step(&rfx, &in, out, NJ));
        in.pos = pos; /* all 0 */
        TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_step(&with_pos, &in, out_pos, NJ));
        TEST_ASSERT_EQUAL_FLOAT_ARRAY(out_pos, out, NJ);
    }
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, 0.2f, out[4]);
    TEST_ASSERT_FLOAT_WITHIN(1e-4f, 0.2f, out[5]);
}

/* No reflex from a zero gain, nor from a side with no force: the references
 * are those of a run without contact sensing, bit for bit. */
void test_zero_gain_or_zero_force_gives_no_reflex(void)
{
    static snake_rfx_t plain;
    static float out_plain[SNAKE_MAX_JOINTS];
    snake_rfx_sense_t in, none;
    int k, pass;
    for (pass = 0; pass < 2; ++pass) {
        start(pass == 0 ? 0.0f : 0.4f, 0.0f);
        plain = rfx;
        for (k = 0; k < (int)NL; ++k) {
            force[k] = pass == 0 ? 20.0f : 0.0f;
            side[k] = (k & 1) ? 1.0f : -1.0f;
        }
        for (k = 0; k < 100; ++k) {
            in = sense(1);
            none = sense(0);
            TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_step(&rfx, &in, out, NJ));
            TEST_ASSERT_EQUAL(SNAKE_OK, snake_rfx_step(&plain, &none, out_plain, NJ));
            TEST_ASSERT_EQUAL_FLOAT_ARRAY(out_plain, out, NJ);
        }
        TEST_ASSERT_EQUAL_MEMORY(plain.rfx, rfx.rfx, sizeof rfx.rfx);
    }
}

/* A phase corrupted negative behind the API (the step keeps it in [0, 2
 * pi)): the head's wave restarts at phase 0, not at a negative angle. */
void test_a_negative_phase_restarts_the_wave_at_zero(void)
{
    start(0.0f, 0.0f);
    step_ok(0);
    rfx.phase = -1.0f; /* fmodf(-1 + omega dt, 2 pi) < 0 */
    step_ok(0);
    TEST_ASSERT_EQUAL_FLOAT(0.0f, rfx.phase);
    TEST_ASSERT_EQUAL_FLOAT(0.0f, out[NJ - 1u]);
    step_ok(0);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, cfg.amp * sinf(cfg.omega * DT), out[NJ - 1u]);
}

/* A controller corrupted behind the API: a link count beyond
 * SNAKE_MAX_LINKS (the step wrote its joint arrays with it: ASan, a store
 * beyond the stack's rn[]) or below 2, or a ring index beyond the ring:
 * refused as SNAKE_E_RANGE, nothing changed. */
void test_step_refuses_a_corrupted_controller(void)
{
    static float big[2u * SNAKE_MAX_LINKS];
    snake_rfx_sense_t in;
    int k;
    start(0.3f, 0.0f);
    for (k = 0; k < 5; ++k) step_ok(1);
    in = sense(1);
    in.phi = big;
    in.force = big;
    in.side = big;
    in.pos = big;
    rfx.cfg.n_links = (uint16_t)(SNAKE_MAX_LINKS + 1u);
    copy = rfx;
    for (k = 0; k < (int)SNAKE_MAX_JOINTS; ++k) out[k] = 7.0f;
    TEST_ASSERT_EQUAL(SNAKE_E_RANGE, snake_rfx_step(&rfx, &in, out, SNAKE_MAX_LINKS));
    TEST_ASSERT_EQUAL_MEMORY(&copy, &rfx, sizeof rfx);
    rfx.cfg.n_links = 1u; /* below the range: no joint */
    copy = rfx;
    TEST_ASSERT_EQUAL(SNAKE_E_RANGE, snake_rfx_step(&rfx, &in, out, 0u));
    TEST_ASSERT_EQUAL_MEMORY(&copy, &rfx, sizeof rfx);
    rfx.cfg.n_links = NL;
    rfx.head = SNAKE_RFX_RING;
    rfx.since = 0u; /* no sample this tick: the ring read at head */
    rfx.every = 5u;
    copy = rfx;
    in = sense(1);
    TEST_ASSERT_EQUAL(SNAKE_E_RANGE, snake_rfx_step(&rfx, &in, out, NJ));
    TEST_ASSERT_EQUAL_MEMORY(&copy, &rfx, sizeof rfx);
    for (k = 0; k < (int)SNAKE_MAX_JOINTS; ++k) TEST_ASSERT_EQUAL_FLOAT(7.0f, out[k]);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_config_default_and_its_refusals);
    RUN_TEST(test_init_refuses_each_bad_field_and_changes_nothing);
    RUN_TEST(test_head_joint_is_the_sine_wave);
    RUN_TEST(test_the_wave_travels_tail_ward_by_tau_per_joint);
    RUN_TEST(test_follow_one_propagates_the_measured_angles);
    RUN_TEST(test_heading_offset_sign_clamp_and_wrap);
    RUN_TEST(test_reflex_wraps_the_obstacle_with_its_weights);
    RUN_TEST(test_reflex_low_pass);
    RUN_TEST(test_joint_limit_holds_under_full_reflex);
    RUN_TEST(test_step_refusals_change_nothing);
    RUN_TEST(test_delay_extremes);
    RUN_TEST(test_config_default_clamps_the_speed);
    RUN_TEST(test_step_refuses_a_nonfinite_side_position_or_reference);
    RUN_TEST(test_no_positions_put_each_contact_at_its_link_s_centre);
    RUN_TEST(test_zero_gain_or_zero_force_gives_no_reflex);
    RUN_TEST(test_a_negative_phase_restarts_the_wave_at_zero);
    RUN_TEST(test_step_refuses_a_corrupted_controller);
    return UNITY_END();
}
