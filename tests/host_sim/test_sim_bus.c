/* SPDX-License-Identifier: MIT
 * test_sim_bus.c - Unity tests of the closed loop's host side
 * (host_sim/snakesim/sim_bus.c, run_bus.c, the bus options): the option
 * rules, the plant/controller exchange in memory (heading from the bus,
 * the references acted on), the seeded fault line (rates, delay, blackout,
 * reproducibility), and that an in-process --bus-quantize run repeats bit
 * for bit. The split runs over SocketCAN: the vcan suite (bus_cases.py).
 */
#include "unity.h"

#include <math.h>
#include <string.h>

#include "options.h"
#include "run.h"
#include "sim_bus.h"

static snake_sim_opts_t o;
static char err[512];
static snake_sim_run_t r1, r2;

void setUp(void)
{
    memset(err, 0, sizeof err);
}
void tearDown(void)
{
}

static snake_status_t parse(int argc, const char *const *args)
{
    char *argv[32];
    int i;
    for (i = 0; i < argc; ++i) argv[i] = (char *)(size_t)args[i];
    return snake_sim_opts_parse(&o, argc, argv, err, sizeof err);
}

static void test_bus_options(void)
{
    const char *a[] = {"snakesim", "--plant-can", "vcan0"};
    const char *b[] = {"snakesim", "--plant-can", "vcan0", "--realtime"};
    const char *c[] = {"snakesim", "--lockstep", "--realtime"};
    const char *d[] = {"snakesim", "--bus-loss", "5"};
    const char *e[] = {
        "snakesim", "--bus-quantize", "--bus-loss", "5",           "--bus-latency-ms",
        "20",       "--bus-blackout", "20:0.5",     "--imu-noise", "1"};
    const char *f[] = {"snakesim", "--t-hold", "10", "--t-limp", "10"};
    const char *g[] = {"snakesim", "--plant-can", "vcan0", "--bus-quantize"};
    const char *h[] = {"snakesim", "--start-timeout", "5"};
    /* the period goes into 16 bits of microseconds (fuzz_snakesim_args) */
    const char *i[] = {"snakesim", "--bus-quantize", "--dt", "1"};
    const char *j[] = {"snakesim", "--can", "vcan0", "--dt", "0.0656"};
    const char *k[] = {"snakesim", "--plant-can", "vcan0", "--dt", "0.065"};
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, parse(3, a));
    TEST_ASSERT_EQUAL_INT(1, o.lockstep);
    TEST_ASSERT_EQUAL_DOUBLE(30.0, o.start_timeout);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, parse(4, b));
    TEST_ASSERT_EQUAL_INT(0, o.lockstep);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, parse(3, c));
    TEST_ASSERT_NOT_NULL(strstr(err, "exclude each other"));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, parse(3, d));
    TEST_ASSERT_NOT_NULL(strstr(err, "need --bus-quantize"));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, parse(10, e));
    TEST_ASSERT_EQUAL_DOUBLE(0.05, o.bus_loss);
    TEST_ASSERT_EQUAL_DOUBLE(0.02, o.bus_latency);
    TEST_ASSERT_EQUAL_DOUBLE(20.0, o.blackout_t);
    TEST_ASSERT_EQUAL_DOUBLE(0.5, o.blackout_len);
    TEST_ASSERT_DOUBLE_WITHIN(1e-12, SNAKE_SIM_DEG, o.imu_noise);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, parse(5, f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, parse(4, g));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, parse(3, h)); /* at least 10 s */
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, parse(4, i));
    TEST_ASSERT_NOT_NULL(strstr(err, "--dt: at most 0.065535 s on a CAN bus"));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, parse(5, j));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, parse(5, k));
}

static void test_fault_line(void)
{
    static sim_fault_line_t l1, l2;
    snake_canfd_frame_t f, in[10];
    long k, got1 = 0, got_late = 0;
    const char *a[] = {"snakesim", "--bus-quantize", "--bus-loss", "20", "--bus-latency-ms",
                       "25",       "--bus-blackout", "0.5:0.1"}; /* ticks 50 .. 59 */
    int i;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, parse(8, a));
    memset(in, 0, sizeof in);
    for (i = 0; i < 10; ++i) in[i].id = 0x140u + (uint32_t)i;
    sim_fault_init(&l1, &o, 1u);
    sim_fault_init(&l2, &o, 1u);
    TEST_ASSERT_EQUAL_INT(3, (int)l1.delay_ticks); /* 25 ms rounds up to 3 ticks */
    for (k = 0; k < 1000; ++k) {
        snake_canfd_frame_t g;
        uint32_t ids1[16], ids2[16];
        int n1 = 0, n2 = 0;
        sim_fault_put(&l1, k, in, 10u);
        sim_fault_put(&l2, k, in, 10u);
        while (sim_fault_get(&l1, k, &f)) {
            ids1[n1++] = f.id;
            got1++;
            if (k >= 50 && k < 60) got_late++;
        }
        while (sim_fault_get(&l2, k, &g)) ids2[n2++] = g.id;
        TEST_ASSERT_EQUAL_INT(n1, n2); /* the same seed: the same frames */
        if (n1 > 0) TEST_ASSERT_EQUAL_HEX32_ARRAY(ids1, ids2, n1);
    }
    TEST_ASSERT_EQUAL_INT(0, (int)got_late);      /* nothing delivered in the blackout */
    TEST_ASSERT_INT_WITHIN(300, 7920, (int)got1); /* 80 % of 9,900 outside the blackout */
    TEST_ASSERT_EQUAL_UINT64(10000u, l1.sent);
}

static void run_quantized(snake_sim_run_t *r, double duration)
{
    const char *a[] = {"snakesim", "--bus-quantize", "--bus-loss", "10", "--duration", "3"};
    (void)duration;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, parse(6, a));
    memset(r, 0, sizeof *r);
    r->opts = o;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_sim_setup(r, err, sizeof err));
    TEST_ASSERT_EQUAL_INT(1, r->bus_on);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_sim_run(r, err, sizeof err));
}

static void test_quantized_run_repeats_and_reads_the_bus(void)
{
    int i;
    run_quantized(&r1, 3.0);
    run_quantized(&r2, 3.0);
    TEST_ASSERT_EQUAL_MEMORY(r1.x, r2.x, sizeof r1.x);
    TEST_ASSERT_EQUAL_INT(300, (int)r1.done);
    TEST_ASSERT_TRUE(r1.up.lost > 0u && r1.down.lost > 0u);
    /* the controller's heading estimate is the model's to the bus resolution */
    TEST_ASSERT_DOUBLE_WITHIN(0.01, snake_sim_wrap(snake_model_heading(&r1.p, r1.x)),
                              (double)r1.ctl.cn.health.heading);
    /* the joint nodes hold references the controller sent, within the joint limit */
    for (i = 0; i < r1.plant.n_joints; ++i) {
        TEST_ASSERT_TRUE(fabsf(r1.plant.jn[i].ref) <= (float)o.joint_limit);
        TEST_ASSERT_TRUE(r1.plant.jn[i].have_ref);
    }
    TEST_ASSERT_TRUE(r1.plant.state_ticks[SNAKE_JN_STALE_REF] > 0);
}

/* A 600 ms blackout in process: every node SAFE_HOLD within T_hold, LIMP at T_limp, OK again
 * after; the controller saw stale feedback and IMU; no reference beyond the joint limit. */
static void test_blackout_in_process(void)
{
    const char *a[] = {"snakesim", "--bus-quantize", "--bus-blackout", "2:0.6", "--duration", "5"};
    snake_canfd_frame_t out[SNAKE_CN_MAX_FRAMES];
    long k;
    int i, saw_hold = 0, saw_limp = 0;
    (void)out;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, parse(6, a));
    memset(&r1, 0, sizeof r1);
    r1.opts = o;
    r1.ticks = 0;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_sim_setup(&r1, err, sizeof err));
    for (k = 0; k < r1.ticks; ++k) {
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_sim_tick_bus(&r1, k, err, sizeof err));
        for (i = 0; i < r1.plant.n_joints; ++i) {
            const snake_jn_t *jn = &r1.plant.jn[i];
            TEST_ASSERT_TRUE(fabsf(jn->ref) <= (float)o.joint_limit);
            if (k == 200 + 5)
                TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_SAFE_HOLD, jn->state);           /* 5 ticks in */
            if (k == 200 + 55) TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_LIMP, jn->state); /* 55 ticks in */
            if (k == 262) TEST_ASSERT_EQUAL_UINT8(SNAKE_JN_OK, jn->state); /* 2 ticks after */
            saw_hold |= jn->state == SNAKE_JN_SAFE_HOLD;
            saw_limp |= jn->state == SNAKE_JN_LIMP;
        }
    }
    TEST_ASSERT_TRUE(saw_hold && saw_limp);
    TEST_ASSERT_TRUE(r1.ctl.ticks_fb_stale >= 55 && r1.ctl.ticks_imu_stale >= 55);
    TEST_ASSERT_EQUAL_HEX8(0u, r1.ctl.cn.health.flags); /* all fresh again at the end */
}

/* A long latency delays every frame and loses none: 64 links, 1 s one way, no loss. */
static void test_long_latency_loses_nothing(void)
{
    const char *a[] = {"snakesim",         "--bus-quantize", "--links",    "64",
                       "--bus-latency-ms", "1000",           "--duration", "5"};
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, parse(8, a));
    memset(&r1, 0, sizeof r1);
    r1.opts = o;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_sim_setup(&r1, err, sizeof err));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_sim_run(&r1, err, sizeof err));
    TEST_ASSERT_EQUAL_UINT64(500u * 64u, r1.up.sent); /* 63 feedback frames and the IMU a tick */
    TEST_ASSERT_EQUAL_UINT64(0u, r1.up.lost);
    TEST_ASSERT_EQUAL_UINT64(0u, r1.down.lost);
    TEST_ASSERT_TRUE(r1.down.sent > 0u);
}

/* Beyond what the queue holds: refused by name, before the run. */
static void test_latency_beyond_the_queue_is_refused(void)
{
    const char *a[] = {"snakesim", "--bus-quantize", "--links", "64", "--bus-latency-ms", "10000"};
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, parse(6, a));
    TEST_ASSERT_NOT_NULL(strstr(err, "--bus-latency-ms: "));
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_bus_options);
    RUN_TEST(test_fault_line);
    RUN_TEST(test_quantized_run_repeats_and_reads_the_bus);
    RUN_TEST(test_blackout_in_process);
    RUN_TEST(test_long_latency_loses_nothing);
    RUN_TEST(test_latency_beyond_the_queue_is_refused);
    return UNITY_END();
}
