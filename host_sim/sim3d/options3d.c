/* SPDX-License-Identifier: MIT
 * options3d.c - snakesim3d's command line (options3d.h): the rows, the
 * defaults, where each option applies, the checks across options.
 */
#include "options3d.h"

#include <math.h>
#include <string.h>

#include "opt_table.h"
#include "sim_const.h"
#include "snake/can_pitch.h"
#include "snake/config.h"

#define DEG      SIM_DEG
#define F(field) offsetof(snake3d_opts_t, field)

/* Where an option applies: the scenarios, one bit each. */
#define AT_UND  (1u << SC3_UNDULATION)
#define AT_ROLL (1u << SC3_ROLLING)
#define AT_SW   (1u << SC3_SIDEWINDING)

enum { G_SCENARIO, G_ROBOT, G_SIM, G_CTRL, G_OUT, G_COUNT };

static const char *const groups[G_COUNT] = {"scenario", "robot and ground", "simulation",
                                            "controller", "output"};

static const char *const where_names[SC3_COUNT] = {
    "--scenario lateral-undulation", "--scenario lateral-rolling", "--scenario sidewinding"};

static const opt_word_t w_scenario[] = {{"lateral-undulation", SC3_UNDULATION},
                                        {"lateral-rolling", SC3_ROLLING},
                                        {"sidewinding", SC3_SIDEWINDING},
                                        {NULL, 0}};
static const opt_word_t w_servo[] = {{"tick", 0}, {"step", 1}, {NULL, 0}};
static const opt_word_t w_cone[] = {{"pyramidal", 0}, {"elliptic", 1}, {NULL, 0}};
static const opt_word_t w_solver[] = {{"pgs", 0}, {"cg", 1}, {"newton", 2}, {NULL, 0}};
static const opt_word_t w_onoff[] = {{"off", 0}, {"on", 1}, {NULL, 0}};
static const opt_word_t w_root[] = {{"tail", 0}, {"middle", 1}, {NULL, 0}};

const char *snake3d_scenario_name(int sc)
{
    return (sc >= 0 && sc < SC3_COUNT) ? w_scenario[sc].word : "?";
}

#define NUM(n, a, f, l, h, s, g, w, txt)                                                    \
    {                                                                                       \
        .name = n, .kind = OPT_NUM, .arg = a, .lo = l, .hi = h, .scale = s, .offset = F(f), \
        .group = g, .where = w, .help = txt                                                 \
    }
#define INT(n, a, f, l, h, g, w, txt)                                                       \
    {                                                                                       \
        .name = n, .kind = OPT_INT, .arg = a, .lo = l, .hi = h, .offset = F(f), .group = g, \
        .where = w, .help = txt                                                             \
    }
#define FLAG(n, f, g, txt)                                                                \
    {                                                                                     \
        .name = n, .kind = OPT_FLAG, .offset = F(f), .group = g, .where = 0u, .help = txt \
    }

/* The rows, one array per group (named after it), in --help order. */
/* G_SCENARIO */
static const opt_row_t scenario_rows[] = {
    {.name = "--scenario",
     .kind = OPT_WORD,
     .words = w_scenario,
     .offset = F(scenario),
     .deflt = "lateral-undulation",
     .early = 1,
     .group = G_SCENARIO,
     .help = "the planar lateral undulation of Fig. 7 in 3-D (against snakesim), lateral "
             "rolling, or sidewinding (docs/sim3d.md); it sets the other defaults"},
};

/* G_ROBOT */
static const opt_row_t robot_rows[] = {
    INT("--links", "N", links, 2, SNAKE_MAX_LINKS, G_ROBOT, 0u, "links of 0.2 m"),
    NUM("--radius", "M", mj.radius, 0.005, 0.09, 1.0, G_ROBOT, 0u, "capsule radius of the links"),
    NUM("--mu", "X", mu, 0.0, 10.0, 1.0, G_ROBOT, AT_ROLL | AT_SW, "isotropic Coulomb friction"),
    NUM("--mu-t", "X", mj.mu_t, 0.0, 10.0, 1.0, G_ROBOT, AT_UND,
        "anisotropic Coulomb friction along each link"),
    NUM("--mu-n", "X", mj.mu_n, 0.0, 10.0, 1.0, G_ROBOT, AT_UND,
        "anisotropic Coulomb friction across each link"),
};

/* G_SIM */
static const opt_row_t sim_rows[] = {
    NUM("--duration", "S", duration, 0.0, 1e6, 1.0, G_SIM, 0u,
        "simulated time, at least one control period"),
    NUM("--dt", "S", dt, 1e-4, 0.1, 1.0, G_SIM, 0u, "control period"),
    INT("--substeps", "K", substeps, 1, 1000, G_SIM, 0u, "MuJoCo steps per control period"),
    NUM("--tolerance", "X", mj.tolerance, 1e-12, 1e-2, 1.0, G_SIM, 0u, "MuJoCo solver tolerance"),
    {.name = "--cone",
     .kind = OPT_WORD,
     .words = w_cone,
     .offset = F(mj.cone),
     .group = G_SIM,
     .help = "MuJoCo's friction cone"},
    {.name = "--solver",
     .kind = OPT_WORD,
     .words = w_solver,
     .offset = F(mj.solver),
     .group = G_SIM,
     .help = "MuJoCo's constraint solver"},
    INT("--iterations", "K", mj.iterations, 1, 1000, G_SIM, 0u, "MuJoCo solver iteration limit"),
    INT("--ls-iterations", "K", mj.ls_iterations, 1, 1000, G_SIM, 0u,
        "MuJoCo line-search iteration limit (cg, newton)"),
    {.name = "--self-contact",
     .kind = OPT_WORD,
     .words = w_onoff,
     .offset = F(mj.self_contact),
     .group = G_SIM,
     .help = "contacts between non-adjacent links (off: floor contacts only)"},
    {.name = "--root",
     .kind = OPT_WORD,
     .words = w_root,
     .offset = F(mj.root_middle),
     .group = G_SIM,
     .help = "the link that carries MuJoCo's free joint: link 1 or link N/2 + 1 (the same robot, "
             "a shallower kinematic tree)"},
};

/* G_CTRL */
static const opt_row_t ctrl_rows[] = {
    NUM("--steer", "X", steer, -0.9, 0.9, 1.0, G_CTRL, AT_ROLL,
        "end amplitudes (1 - X) at the tail, (1 + X) at the head; the gait refuses an end "
        "angle 60 deg x (1 + |X|) of 90 deg or more"),
    NUM("--twist", "DEG", twist, -90.0, 90.0, DEG, G_CTRL, AT_ROLL,
        "phase of the head end ahead of the tail end"),
    NUM("--v-shape", "M/S", v_shape, 0.0, 10.0, 1.0, G_CTRL, AT_UND | AT_SW,
        "head speed along the shape curve"),
    NUM("--k-theta", "K", k_theta, 0.0, 10.0, 1.0, G_CTRL, AT_UND,
        "directional controller (18): gain"),
    NUM("--turn-at", "T", turn_at, 0.0, 1e6, 1.0, G_CTRL, AT_UND,
        "time of the heading reference's step, s"),
    NUM("--turn-to", "DEG", turn_to, -180.0, 180.0, DEG, G_CTRL, AT_UND,
        "the heading reference from --turn-at on; 0 before it"),
    NUM("--lift", "X", lift, 0.0, 4.0, 1.0, G_CTRL, AT_SW,
        "vertical wave amplitude, in link lengths"),
    NUM("--beta", "DEG", beta_max, 0.0, 80.0, DEG, G_CTRL, AT_SW,
        "the vertical wave's slope at its crests"),
    NUM("--kp", "X", kp, 0.0, 1e5, 1.0, G_CTRL, 0u, "joint controller (15): proportional gain"),
    NUM("--kd", "X", kd, 0.0, 1e4, 1.0, G_CTRL, 0u, "joint controller (15): derivative gain"),
    NUM("--u-max", "NM", u_max, 1e-6, 1e5, 1.0, G_CTRL, 0u, "joint torque limit"),
    {.name = "--servo",
     .kind = OPT_WORD,
     .words = w_servo,
     .offset = F(servo_step),
     .group = G_CTRL,
     .help = "the joint controller once per control tick (held) or at every MuJoCo step"},
};

/* G_OUT */
static const opt_row_t out_rows[] = {
    {.name = "--csv",
     .kind = OPT_FILE,
     .arg = "FILE",
     .offset = F(csv),
     .group = G_OUT,
     .help = "one row per control tick (columns: docs/sim3d.md), written all or nothing"},
    {.name = "--qpos-csv",
     .kind = OPT_FILE,
     .arg = "FILE",
     .offset = F(qpos_csv),
     .group = G_OUT,
     .help = "MuJoCo's qpos, one row per control tick, to pose the model again (snaketools "
             "sim3d-render), written all or nothing"},
    {.name = "--can",
     .kind = OPT_IFACE,
     .arg = "IFACE",
     .offset = F(can_iface),
     .group = G_OUT,
     .help = "publish the yaw and pitch references on SocketCAN (e.g. vcan0), the planar "
             "simulator's schedule plus the pitch channel (docs/sim3d.md)"},
    {.name = "--can-log",
     .kind = OPT_FILE,
     .arg = "FILE",
     .offset = F(can_log),
     .group = G_OUT,
     .help = "the same frames as a candump -l log, stamped with the simulated time (with or "
             "without --can), written all or nothing"},
    {.name = "--can-base-id",
     .kind = OPT_INT,
     .arg = "ID",
     .lo = 0,
     .hi = SNAKE_CAN_PITCH_MAX_BASE_ID,
     .hex = 1,
     .offset = F(can_base),
     .group = G_OUT,
     .help = "CAN base identifier, decimal or 0x hex (--can, --can-log)"},
    FLAG("--quiet", quiet, G_OUT, "no summary on stdout (errors are still printed)"),
    FLAG("--print-mjcf", print_mjcf, G_OUT, "print the generated MJCF model and exit"),
};
#undef NUM
#undef INT
#undef FLAG

#define BLOCK(a)                  \
    {                             \
        a, sizeof a / sizeof a[0] \
    }
static const opt_block_t blocks[] = {BLOCK(scenario_rows), BLOCK(robot_rows), BLOCK(sim_rows),
                                     BLOCK(ctrl_rows), BLOCK(out_rows)};
#undef BLOCK

static const opt_table_t table = {
    .prog = "snakesim3d",
    .usage = "usage: snakesim3d [--scenario NAME] [options]\n"
             "The 3-D snake robot in MuJoCo in closed loop with the firmware's 3-D controller\n"
             "(docs/sim3d.md). Each option's range and default; 'only with' names where it\n"
             "applies (elsewhere it is refused).\n",
    .epilog = "Numbers and integers are decimal; an option's value may not start with \"--\"\n"
              "(write ./--name for such a file).\n"
              "Exit status: 0 done; 2 invalid arguments (or a configuration the firmware or\n"
              "MuJoCo refuses); 3 the simulation diverged; 4 an output (the CSVs, the CAN\n"
              "bus or log, or stdout) failed; 130 interrupted (SIGINT, SIGTERM). No output\n"
              "file is left half-written.\n",
    .blocks = blocks,
    .n_blocks = sizeof blocks / sizeof blocks[0],
    .groups = groups,
    .n_groups = G_COUNT,
    .where_names = where_names,
    .n_where = SC3_COUNT,
};

/* The defaults of scenario sc. */
static void defaults(snake3d_opts_t *o, int sc)
{
    const int und = sc == SC3_UNDULATION;
    memset(o, 0, sizeof *o);
    o->scenario = sc;
    o->duration = und ? 70.0 : (sc == SC3_ROLLING ? 32.0 : 60.0);
    o->links = 10;
    o->dt = 0.01;
    /* 2 ms physics steps under the held torque, 1 ms under the servo
     * (docs/sim3d.md, "Speed": the settings study) */
    o->substeps = und ? 5 : 10;
    o->servo_step = !und;
    o->kp = und ? 20.0 : 100.0;
    o->kd = und ? 0.15 : 1.0;
    o->u_max = 20.0;
    o->joint_limit = 90.0 * DEG;
    o->v_shape = 0.15;
    o->k_theta = 0.2;
    o->turn_at = 30.0;
    o->turn_to = 45.0 * DEG;
    o->lift = 0.5;
    o->beta_max = 30.0 * DEG;
    o->mu = 0.5;
    o->can_base = 0x100;
    snake_mjcf_default(&o->mj);
}

/* The model's parameters from the options, and the checks across them. */
static int finish(snake3d_opts_t *o, char *err, size_t errlen)
{
    o->mj.n_links = o->links;
    o->mj.anisotropic = o->scenario == SC3_UNDULATION;
    if (!o->mj.anisotropic) {
        o->mj.mu_t = o->mu;
        o->mj.mu_n = o->mu;
    }
    if ((o->can_iface != NULL || o->can_log != NULL) && floor(o->dt * 1e6 + 0.5) > 65535.0) {
        return opt_error(&table, err, errlen,
                         "--dt %g s: the CAN STATUS frame's period holds at most 65535 us", o->dt);
    }
    if (floor(o->duration / o->dt + 0.5) < 1.0) {
        return opt_error(&table, err, errlen,
                         "--duration: %g s is less than one control period (--dt %g s)",
                         o->duration, o->dt);
    }
    return 0;
}

int snake3d_opts_parse(snake3d_opts_t *o, int argc, char **argv, char *err, size_t errlen)
{
    static opt_given_t given; /* large */
    int rc;
    if (o == NULL || argv == NULL || err == NULL || errlen == 0u) return -1;
    err[0] = '\0';
    memset(o, 0, sizeof *o);
    o->scenario = SC3_UNDULATION;
    rc = opt_parse_early(&table, o, argc, argv, err, errlen);
    if (rc == OPT_ERROR) return -1;
    if (rc != OPT_PARSED) {
        o->help = rc;
        return 0;
    }
    defaults(o, o->scenario);
    if (opt_parse_rest(&table, o, argc, argv, &given, err, errlen) != OPT_PARSED) return -1;
    if (opt_check_where(&table, &given, 1u << o->scenario, err, errlen) != OPT_PARSED) return -1;
    return finish(o, err, errlen) == 0 ? 0 : -1;
}

int snake3d_print_help(FILE *f, int what)
{
    static snake3d_opts_t defs[SC3_COUNT];
    const void *ptr[SC3_COUNT];
    const char *names[SC3_COUNT];
    int k;
    if (what == OPT_LIST) return opt_list(f, &table);
    for (k = 0; k < SC3_COUNT; ++k) {
        defaults(&defs[k], k);
        ptr[k] = &defs[k];
        names[k] = snake3d_scenario_name(k);
    }
    return opt_help(f, &table, ptr, names, SC3_COUNT, what == OPT_HELP_MARKDOWN);
}
