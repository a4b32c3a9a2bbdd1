/* SPDX-License-Identifier: MIT
 * test_snakesim.c - Unity tests of snakesim's pieces (host_sim/snakesim/):
 * option parsing and its messages, the scenario set-up, the curve logging
 * through the firmware's accessors, the divergence check. The CLI as a whole
 * (exit codes, outputs) is tests/host_sim/test_snakesim_cli.py.
 */
#include "unity.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "integrator.h"
#include "options.h"
#include "run.h"
#include "scenario.h"
#include "sim_log.h"

static snake_sim_opts_t o;
static snake_sim_ctrl_t ctrl;
static char err[512];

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
    for (i = 0; i < argc; ++i) argv[i] = (char *)(size_t)args[i]; /* (the parser does not write) */
    return snake_sim_opts_parse(&o, argc, argv, err, sizeof err);
}

static void test_scenario_defaults(void)
{
    const char *a[] = {"snakesim"};
    const char *c[] = {"snakesim", "--scenario", "concertina"};
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, parse(1, a));
    TEST_ASSERT_EQUAL_INT(SNAKE_SC_UNDULATION, o.scenario);
    TEST_ASSERT_EQUAL_INT(10, o.links);
    TEST_ASSERT_EQUAL_DOUBLE(70.0, o.duration);
    TEST_ASSERT_EQUAL_DOUBLE(1.0, o.mu_n);
    TEST_ASSERT_EQUAL_INT(2, o.n_sched);
    TEST_ASSERT_EQUAL_DOUBLE(45.0 * SNAKE_SIM_DEG, snake_sim_sched_at(&o, 30.0));
    TEST_ASSERT_EQUAL_DOUBLE(0.0, snake_sim_sched_at(&o, 29.99));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, parse(3, c));
    TEST_ASSERT_EQUAL_INT(20, o.links);
    TEST_ASSERT_EQUAL_DOUBLE(0.1, o.mu_n);
    TEST_ASSERT_EQUAL_DOUBLE(0.0, o.k_theta);
    TEST_ASSERT_EQUAL_INT(1, o.n_sched);
    TEST_ASSERT_EQUAL_STRING("lateral-rolling", snake_sim_scenario_name(SNAKE_SC_ROLLING));
    TEST_ASSERT_EQUAL_STRING("?", snake_sim_scenario_name(SNAKE_SC_COUNT));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_sim_opts_default(&o, SNAKE_SC_COUNT));
}

static void test_values_units_and_order(void)
{
    const char *a[] = {"snakesim",   "--links", "12",         "--joint-limit", "45",
                       "--friction", "viscous", "--heading",  "0:10,5:-20",    "--can-base-id",
                       "0x200",      "--quiet", "--scenario", "serpenoid",     "--integrator",
                       "rk4",        "--csv",   "x.csv",      "--can",         "vcan0"};
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, parse(20, a));
    TEST_ASSERT_EQUAL_INT(SNAKE_SC_SERPENOID, o.scenario); /* found first, wherever it is */
    TEST_ASSERT_EQUAL_INT(12, o.links);
    TEST_ASSERT_DOUBLE_WITHIN(1e-15, 45.0 * SNAKE_SIM_DEG, o.joint_limit);
    TEST_ASSERT_EQUAL_INT(SNAKE_FRICTION_VISCOUS, o.friction);
    TEST_ASSERT_EQUAL_INT(SNAKE_INT_RK4, o.integrator);
    TEST_ASSERT_EQUAL_INT(2, o.n_sched);
    TEST_ASSERT_DOUBLE_WITHIN(1e-15, -20.0 * SNAKE_SIM_DEG, snake_sim_sched_at(&o, 6.0));
    TEST_ASSERT_EQUAL_UINT(0x200u, o.can_base);
    TEST_ASSERT_EQUAL_INT(1, o.quiet);
    TEST_ASSERT_EQUAL_STRING("x.csv", o.csv);
}

static void test_help_stops_parsing(void)
{
    const char *a[] = {"snakesim", "--links", "999", "-h"};
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, parse(4, a));
    TEST_ASSERT_EQUAL_INT(1, o.help);
}

/* The per-group row arrays joined into snakesim's table (and snakectl's
 * shape: the shared blocks, the others foreign): no row twice, none in a
 * block of another group, every group shown, the join's count the sum. */
static void test_option_groups_join_once(void)
{
    const opt_table_t *t = &snake_sim_table;
    opt_table_t ctl = snake_sim_table, bad = snake_sim_table;
    opt_block_t twice[2];
    size_t n = 0, sum = 0, b, k, seen[SNAKE_SIM_N_GROUPS] = {0};
    TEST_ASSERT_EQUAL_INT_MESSAGE(OPT_PARSED, opt_check_table(t, &n, err, sizeof err), err);
    TEST_ASSERT_EQUAL_UINT64(SNAKE_SIM_N_SHARED_BLOCKS + SNAKE_SIM_N_OWN_BLOCKS, t->n_blocks);
    for (b = 0; b < t->n_blocks; ++b) {
        const opt_block_t *blk = &t->blocks[b];
        const opt_block_t *want = b < SNAKE_SIM_N_SHARED_BLOCKS
                                      ? &snake_sim_shared_blocks[b]
                                      : &snake_sim_own_blocks[b - SNAKE_SIM_N_SHARED_BLOCKS];
        TEST_ASSERT_EQUAL_PTR(want->rows, blk->rows);
        TEST_ASSERT_EQUAL_UINT64(want->n, blk->n);
        for (k = 0; k < blk->n; ++k) {
            TEST_ASSERT_EQUAL_INT_MESSAGE(blk->rows[0].group, blk->rows[k].group,
                                          blk->rows[k].name);
            TEST_ASSERT_EQUAL_PTR(&blk->rows[k], opt_find(t, blk->rows[k].name));
        }
        seen[blk->rows[0].group] += blk->n;
        sum += blk->n;
    }
    TEST_ASSERT_EQUAL_UINT64(sum, n);
    for (k = 0; k < SNAKE_SIM_N_GROUPS; ++k) TEST_ASSERT_TRUE(seen[k] > 0u);

    ctl.blocks = snake_sim_shared_blocks;
    ctl.n_blocks = SNAKE_SIM_N_SHARED_BLOCKS;
    ctl.foreign = snake_sim_own_blocks;
    ctl.n_foreign = SNAKE_SIM_N_OWN_BLOCKS;
    TEST_ASSERT_EQUAL_INT_MESSAGE(OPT_PARSED, opt_check_table(&ctl, NULL, err, sizeof err), err);

    /* the check can fail: a block joined twice, a block foreign too, an empty block */
    twice[0] = twice[1] = snake_sim_own_blocks[0];
    bad.blocks = twice;
    bad.n_blocks = 2;
    TEST_ASSERT_EQUAL_INT(OPT_ERROR, opt_check_table(&bad, &n, err, sizeof err));
    TEST_ASSERT_EQUAL_STRING("--mass: more than one row (see snakesim --help)", err);
    ctl.foreign = snake_sim_shared_blocks;
    ctl.n_foreign = SNAKE_SIM_N_SHARED_BLOCKS;
    TEST_ASSERT_EQUAL_INT(OPT_ERROR, opt_check_table(&ctl, NULL, err, sizeof err));
    twice[1].n = 0;
    TEST_ASSERT_EQUAL_INT(OPT_ERROR, opt_check_table(&bad, NULL, err, sizeof err));
    TEST_ASSERT_EQUAL_STRING("block 1 empty (see snakesim --help)", err);
}

static void expect_error(int argc, const char *const *a, const char *msg)
{
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, parse(argc, a));
    TEST_ASSERT_EQUAL_STRING(msg, err);
}

static void test_error_messages(void)
{
    const char *a1[] = {"snakesim", "--links", "99"};
    const char *a2[] = {"snakesim", "--bogus"};
    const char *a3[] = {"snakesim", "--mass"};
    const char *a4[] = {"snakesim", "--friction", "sand"};
    const char *a5[] = {"snakesim", "--heading", "10:0,5:3"};
    const char *a6[] = {"snakesim", "--scenario", "lateral-rolling", "--roll-joint", "30"};
    const char *a7[] = {"snakesim", "--scenario", "x"};
    const char *a8[] = {"snakesim", "--dt", "0.1s"};
    expect_error(3, a1, "--links: expected an integer in 2..64, got '99'");
    expect_error(2, a2, "unknown option '--bogus' (see snakesim --help)");
    expect_error(2, a3, "--mass needs a value (see snakesim --help)");
    expect_error(3, a4,
                 "--friction: expected coulomb or viscous, got 'sand' (see snakesim --help)");
    expect_error(3, a5, "--heading: times must increase, got '10:0,5:3' (see snakesim --help)");
    expect_error(5, a6, "--roll-joint: must be at most --links (see snakesim --help)");
    expect_error(3, a7,
                 "unknown scenario 'x'; choose lateral-undulation, concertina, "
                 "lateral-rolling, serpenoid, peg-field or corridor (see snakesim --help)");
    expect_error(3, a8, "--dt: expected a number in [0.0001, 1], got '0.1s'");
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_sim_opts_parse(&o, 1, NULL, err, sizeof err));
}

/* Counts are decimal (no octal, no hex); CAN identifiers
 * take decimal or 0x hex. Numbers are plain decimal too. */
static void test_counts_are_decimal(void)
{
    const char *a1[] = {"snakesim", "--links", "010"};
    const char *a2[] = {"snakesim", "--links", "08"};
    const char *a3[] = {"snakesim", "--can-base-id", "0x1A0", "--can", "vcan0"};
    const char *a4[] = {"snakesim", "--can-base-id", "0100", "--can", "vcan0"};
    const char *b1[] = {"snakesim", "--links", "0x0a"};
    const char *b2[] = {"snakesim", "--links", " 10"};
    const char *b3[] = {"snakesim", "--mass", "0x10"};
    const char *b4[] = {"snakesim", "--substeps", "1e1"};
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, parse(3, a1));
    TEST_ASSERT_EQUAL_INT(10, o.links);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, parse(3, a2));
    TEST_ASSERT_EQUAL_INT(8, o.links);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, parse(5, a3));
    TEST_ASSERT_EQUAL_UINT(0x1A0u, o.can_base);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, parse(5, a4));
    TEST_ASSERT_EQUAL_UINT(100u, o.can_base);
    expect_error(3, b1, "--links: expected an integer in 2..64, got '0x0a'");
    expect_error(3, b2, "--links: expected an integer in 2..64, got ' 10'");
    expect_error(3, b3, "--mass: expected a number in [0.001, 1000], got '0x10'");
    expect_error(3, b4, "--substeps: expected an integer in 1..10000, got '1e1'");
}

/* An option's value is never taken for another option:
 * "--csv --help" is refused (not help, not a file named --help). */
static void test_value_is_not_an_option(void)
{
    const char *a1[] = {"snakesim", "--csv", "--help"};
    const char *a2[] = {"snakesim", "--curve-csv", "-h"};
    const char *a3[] = {"snakesim", "--heading", "--quiet"};
    const char *a4[] = {"snakesim", "--csv", ""};
    const char *a5[] = {"snakesim", "--csv", "a.csv", "--curve-csv", "a.csv"};
    const char *ok[] = {"snakesim", "--scenario", "serpenoid", "--serp-delta",
                        "-40",      "--csv",      "-x.csv"};
    expect_error(3, a1, "--csv needs a value, got the option '--help' (see snakesim --help)");
    TEST_ASSERT_EQUAL_INT(0, o.help);
    expect_error(3, a2, "--curve-csv needs a value, got the option '-h' (see snakesim --help)");
    expect_error(3, a3, "--heading needs a value, got the option '--quiet' (see snakesim --help)");
    expect_error(3, a4, "--csv: empty file name (see snakesim --help)");
    expect_error(5, a5, "--csv and --curve-csv name the same file 'a.csv' (see snakesim --help)");
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, parse(7, ok));
    TEST_ASSERT_DOUBLE_WITHIN(1e-12, -40.0 * SNAKE_SIM_DEG, o.serp_delta);
    TEST_ASSERT_EQUAL_STRING("-x.csv", o.csv);
}

/* An error message is one line: control characters in an echoed value are
 * replaced. */
static void test_error_is_one_line(void)
{
    const char *a1[] = {"snakesim", "--links", "1\n2"};
    const char *a2[] = {"snakesim", "--bo\rgus\t"};
    expect_error(3, a1, "--links: expected an integer in 2..64, got '1?2'");
    expect_error(2, a2, "unknown option '--bo?gus?' (see snakesim --help)");
}

/* --max-refused FRACTION (default 0: any refused tick
 * fails the run). */
static void test_max_refused(void)
{
    const char *a0[] = {"snakesim"};
    const char *a1[] = {"snakesim", "--max-refused", "0.25"};
    const char *b1[] = {"snakesim", "--max-refused", "1.5"};
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, parse(1, a0));
    TEST_ASSERT_EQUAL_DOUBLE(0.0, o.max_refused);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, parse(3, a1));
    TEST_ASSERT_EQUAL_DOUBLE(0.25, o.max_refused);
    expect_error(3, b1, "--max-refused: expected a number in [0, 1], got '1.5'");
}

/* The directional-control options (docs/directional-control.md) reach the
 * firmware's configuration: predictive mode, lead-in start, --dirctl. */
static void test_directional_options(void)
{
    const char *a[] = {"snakesim", "--dir-mode",   "predictive", "--start", "lead-in",
                       "--dirctl", "0.5,2,0.1,30", "--csv",      "x.csv",   "--csv-torques"};
    const char *b1[] = {"snakesim", "--dirctl", "1,2,3"};
    const char *b2[] = {"snakesim", "--dirctl", "1,2,3,4,5"};
    const char *b3[] = {"snakesim", "--start", "late"};
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, parse(10, a));
    TEST_ASSERT_EQUAL_INT(SNAKE_DIR_PREDICTIVE, o.dir_mode);
    TEST_ASSERT_EQUAL_INT(SNAKE_START_LEAD_IN, o.start_mode);
    TEST_ASSERT_EQUAL_INT(1, o.csv_torques);
    TEST_ASSERT_EQUAL_DOUBLE(0.5, o.dc_g);
    TEST_ASSERT_EQUAL_DOUBLE(2.0, o.dc_k);
    TEST_ASSERT_EQUAL_DOUBLE(0.1, o.dc_k_i);
    TEST_ASSERT_DOUBLE_WITHIN(1e-15, 30.0 * SNAKE_SIM_DEG, o.dc_max_turn);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_sim_ctrl_init(&ctrl, &o));
    TEST_ASSERT_EQUAL_INT(SNAKE_DIR_PREDICTIVE, ctrl.mg.cfg.dir_mode);
    TEST_ASSERT_EQUAL_INT(SNAKE_START_LEAD_IN, ctrl.mg.cfg.start_mode);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.5f, ctrl.mg.cfg.dirctl.turn_gain);
    TEST_ASSERT_TRUE(ctrl.mg.cfg.entry_half > 0u);
    expect_error(3, b1, "--dirctl: expected G,K,KI,MAXDEG, got '1,2,3' (see snakesim --help)");
    expect_error(3, b2, "--dirctl: expected G,K,KI,MAXDEG, got '1,2,3,4,5' (see snakesim --help)");
    expect_error(3, b3, "--start: expected paper or lead-in, got 'late' (see snakesim --help)");
    /* a value the firmware refuses: set-up fails (main exits 2) */
    o.dc_g = 0.01;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_sim_ctrl_init(&ctrl, &o));
}

/* The default start is the lead-in (entering (16) with half its first
 * half-wave); the paper's is --start paper. */
static void test_start_default_is_the_lead_in(void)
{
    const char *d[] = {"snakesim"};
    const char *p[] = {"snakesim", "--start", "paper"};
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, parse(1, d));
    TEST_ASSERT_EQUAL_INT(SNAKE_START_LEAD_IN, o.start_mode);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_sim_ctrl_init(&ctrl, &o));
    TEST_ASSERT_EQUAL_INT(SNAKE_START_LEAD_IN, ctrl.mg.cfg.start_mode);
    TEST_ASSERT_TRUE(ctrl.mg.cfg.entry_half > 0u);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, parse(3, p));
    TEST_ASSERT_EQUAL_INT(SNAKE_START_PAPER, o.start_mode);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_sim_ctrl_init(&ctrl, &o));
    TEST_ASSERT_EQUAL_INT(SNAKE_START_PAPER, ctrl.mg.cfg.start_mode);
    TEST_ASSERT_EQUAL_INT(0, ctrl.mg.cfg.entry_half);
}

static void test_every_scenario_sets_up_and_steps(void)
{
    snake_sim_scenario_t sc;
    for (sc = SNAKE_SC_UNDULATION; sc < SNAKE_SC_COUNT; sc++) {
        snake_model_params_t p;
        snake_vec2_t org;
        float phi_ref[SNAKE_MAX_JOINTS];
        int j;
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_sim_opts_default(&o, sc));
        if (sc == SNAKE_SC_ROLLING) o.roll_joint = o.links / 2;
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_sim_model_params(&o, &p));
        TEST_ASSERT_EQUAL_INT(o.links, p.n);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_sim_ctrl_init(&ctrl, &o));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_sim_ctrl_step(&ctrl, 0.5, 0.0, 0.0, phi_ref));
        for (j = 0; j < o.links - 1; ++j) {
            TEST_ASSERT_TRUE(isfinite(phi_ref[j]) && fabsf(phi_ref[j]) <= (float)o.joint_limit);
        }
        if (sc == SNAKE_SC_SERPENOID) {
            TEST_ASSERT_NULL(snake_sim_ctrl_vsnake(&ctrl, &org));
            /* phi_1 = 30 deg sin(70 deg/s * 0.5 s), no offset at zero heading error */
            TEST_ASSERT_FLOAT_WITHIN(
                1e-5f, (float)(30.0 * SNAKE_SIM_DEG * sin(35.0 * SNAKE_SIM_DEG)), phi_ref[0]);
        } else {
            TEST_ASSERT_NOT_NULL(snake_sim_ctrl_vsnake(&ctrl, &org));
        }
    }
    o.half_length = -1.0;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_sim_model_params(&o, &(snake_model_params_t){0}));
}

/* Every segment the generator makes is logged once, in order. */
static void test_curve_log_has_every_segment_once(void)
{
    snake_sim_log_t lg;
    float phi_ref[SNAKE_MAX_JOINTS];
    uint32_t made = 0u;
    unsigned long rows = 0u;
    char line[256];
    FILE *f = tmpfile();
    long k;
    TEST_ASSERT_NOT_NULL(f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_sim_opts_default(&o, SNAKE_SC_UNDULATION));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_sim_ctrl_init(&ctrl, &o));
    memset(&lg, 0, sizeof lg);
    lg.n = o.links;
    lg.curve.f = f;
    for (k = 0; k < 600; ++k) {
        (void)snake_sim_ctrl_step(&ctrl, 0.01 * (double)k, 0.0, 0.0, phi_ref);
        snake_sim_log_curve(&lg, &ctrl, k, 0.01 * (double)k);
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_mg_segments_appended(&ctrl.mg, &made));
    TEST_ASSERT_TRUE(made > 2u);
    TEST_ASSERT_EQUAL_UINT32(made, lg.next_segment);
    rewind(f);
    while (fgets(line, sizeof line, f) != NULL) {
        unsigned long seg = 0u;
        double t;
        TEST_ASSERT_EQUAL_INT(2, sscanf(line, "%lf,%lu,", &t, &seg));
        TEST_ASSERT_EQUAL_UINT32(rows, seg);
        rows++;
    }
    TEST_ASSERT_EQUAL_UINT32(made, rows);
    TEST_ASSERT_EQUAL_UINT32(rows, lg.curve_rows);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_sim_log_close(&lg, NULL, 0u));
}

static void test_log_open_reports_the_path(void)
{
    snake_sim_log_t lg;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_sim_opts_default(&o, SNAKE_SC_UNDULATION));
    o.csv = "/nonexistent-dir/run.csv";
    TEST_ASSERT_EQUAL_INT(SNAKE_E_IO, snake_sim_log_open(&lg, &o, err, sizeof err));
    TEST_ASSERT_NOT_NULL(strstr(err, "cannot write '/nonexistent-dir/run.csv': "));
}

static void test_wrap_and_state_check(void)
{
    double x[SNAKE_SIM_STATE_LEN(3)] = {0};
    TEST_ASSERT_DOUBLE_WITHIN(1e-12, -SNAKE_SIM_PI + 0.1, snake_sim_wrap(SNAKE_SIM_PI + 0.1));
    TEST_ASSERT_DOUBLE_WITHIN(1e-12, SNAKE_SIM_PI, snake_sim_wrap(-SNAKE_SIM_PI));
    TEST_ASSERT_DOUBLE_WITHIN(1e-12, 0.5, snake_sim_wrap(0.5 + 4.0 * SNAKE_SIM_PI));
    TEST_ASSERT_EQUAL_INT(1, snake_sim_state_sane(x, 3));
    x[0] = 1e6; /* an angle may be large ... */
    TEST_ASSERT_EQUAL_INT(1, snake_sim_state_sane(x, 3));
    x[3 + 2] = 2e4; /* ... a speed may not */
    TEST_ASSERT_EQUAL_INT(0, snake_sim_state_sane(x, 3));
    x[3 + 2] = NAN;
    TEST_ASSERT_EQUAL_INT(0, snake_sim_state_sane(x, 3));
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_scenario_defaults);
    RUN_TEST(test_values_units_and_order);
    RUN_TEST(test_directional_options);
    RUN_TEST(test_start_default_is_the_lead_in);
    RUN_TEST(test_help_stops_parsing);
    RUN_TEST(test_option_groups_join_once);
    RUN_TEST(test_error_messages);
    RUN_TEST(test_counts_are_decimal);
    RUN_TEST(test_value_is_not_an_option);
    RUN_TEST(test_error_is_one_line);
    RUN_TEST(test_max_refused);
    RUN_TEST(test_every_scenario_sets_up_and_steps);
    RUN_TEST(test_curve_log_has_every_segment_once);
    RUN_TEST(test_log_open_reports_the_path);
    RUN_TEST(test_wrap_and_state_check);
    return UNITY_END();
}
