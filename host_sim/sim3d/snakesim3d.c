/*
 * snakesim3d - the 3-D snake robot in MuJoCo, driven in closed loop by the
 * firmware's 3-D shape-curve controller (docs/sim3d.md).
 *
 *   snakesim3d --scenario lateral-rolling|sidewinding|lateral-undulation
 *              [--duration S] [--links N] [--csv F] [options, see --help]
 *
 * Every control tick (10 ms): the robot's heading is measured, the firmware
 * makes yaw and pitch references for each universal joint, and the joint
 * controller (15) of the firmware turns them into torques, applied as
 * generalised forces on the joints' hinges (qfrc_applied). The controller
 * is evaluated once per tick and held (--servo tick, the planar simulator's
 * scheme) or at every physics step (--servo step, a joint module's servo
 * loop; it allows the stiffer gains the 3-D gaits need against gravity).
 *
 * Exit status: 0 done, 2 invalid arguments (one line on stderr, nothing
 * written), 3 divergence, 4 the output cannot be opened/written. The CSV is
 * written to a temporary file beside F and renamed over F only on success.
 */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include <mujoco/mujoco.h>

#include "snake/joint_ctrl.h"
#include "snake/motion3d.h"
#include "snake/gait3d.h"
#include "mjcf3d.h"

#define DEG (3.14159265358979323846 / 180.0)

typedef enum { SC_ROLLING, SC_SIDEWINDING, SC_UNDULATION } scenario_t;

typedef struct {
    scenario_t scenario;
    int have_scenario;
    double duration;
    int links;
    const char *csv;
    double dt;
    int substeps;
    int servo_step;
    double kp, kd, u_max, joint_limit;
    double steer, twist, v_shape, k_theta, turn_at, turn_to, lift, beta_max;
    snake_mjcf_params_t mj;
    int quiet, print_mjcf;
    int set_kp, set_kd, set_servo, set_mu, set_duration;
    double mu;
} opts_t;

static void die_args(const char *fmt, ...)
{
    va_list ap;
    fprintf(stderr, "snakesim3d: ");
    va_start(ap, fmt);
    vfprintf(stderr, fmt, ap);
    va_end(ap);
    fprintf(stderr, " (see --help)\n");
    exit(2);
}

static void usage(void)
{
    printf(
        "usage: snakesim3d --scenario lateral-rolling|sidewinding|lateral-undulation\n"
        "                  [--duration S] [--links N] [--csv FILE]\n"
        "  --steer X          rolling: end amplitudes (1-X) tail, (1+X) head (default 0; the gait\n"
        "                     refuses (exit 2) an end angle 60 deg x (1+|X|) of 90 deg or more)\n"
        "  --twist DEG        rolling: phase of the head end ahead of the tail end (default 0)\n"
        "  --v-shape V        undulation/sidewinding: head speed along the curve, m/s (0.15)\n"
        "  --k-theta K        undulation: directional controller gain (0.2)\n"
        "  --turn-at T --turn-to DEG  undulation: heading reference DEG from T s (30 s, 45 deg)\n"
        "  --lift X --beta DEG  sidewinding: vertical wave amplitude (link lengths, 0.5), slope "
        "(30)\n"
        "  --mu X             isotropic Coulomb friction (rolling, sidewinding; default 0.5)\n"
        "  --mu-t X --mu-n X  undulation: anisotropic friction along / across each link (0.1 / 1)\n"
        "  --kp X --kd X --u-max NM  joint controller (15)\n"
        "  --servo tick|step  controller once per tick (held) or every physics step\n"
        "  --dt S --substeps K  control period (0.01) and physics steps per period (10)\n"
        "  --radius M         capsule radius (0.04)\n"
        "  --tolerance X      MuJoCo solver tolerance (1e-8)\n"
        "  --quiet            no summary on stdout\n"
        "  --print-mjcf       print the generated MJCF model and exit\n");
    exit(0);
}

/* A decimal number: digits, one optional sign, point and exponent; no hex,
 * no inf/nan, nothing after it. */
static int is_decimal(const char *v)
{
    const char *p = v;
    int digits = 0;
    if (*p == '+' || *p == '-') ++p;
    while (*p >= '0' && *p <= '9') {
        ++p;
        ++digits;
    }
    if (*p == '.') {
        ++p;
        while (*p >= '0' && *p <= '9') {
            ++p;
            ++digits;
        }
    }
    if (digits == 0) return 0;
    if (*p == 'e' || *p == 'E') {
        ++p;
        if (*p == '+' || *p == '-') ++p;
        if (!(*p >= '0' && *p <= '9')) return 0;
        while (*p >= '0' && *p <= '9') ++p;
    }
    return *p == '\0';
}

static double parse_num(const char *opt, const char *v, double lo, double hi)
{
    char *end;
    double x;
    errno = 0;
    x = strtod(v, &end);
    if (!is_decimal(v) || errno != 0 || end == v || *end != '\0' || !isfinite(x) || x < lo ||
        x > hi) {
        die_args("%s: '%s' is not a decimal number in [%g, %g]", opt, v, lo, hi);
    }
    return x;
}

/* A decimal integer in [lo, hi] (no sign other than '-', no point, no
 * exponent, no hex or octal reading of a leading 0). */
static int parse_int(const char *opt, const char *v, long lo, long hi)
{
    char *end;
    long x;
    const char *p = (*v == '-' || *v == '+') ? v + 1 : v;
    errno = 0;
    x = strtol(v, &end, 10);
    if (*p < '0' || *p > '9' || errno != 0 || *end != '\0' || x < lo || x > hi) {
        die_args("%s: '%s' is not a decimal integer in [%ld, %ld]", opt, v, lo, hi);
    }
    return (int)x;
}

static void defaults(opts_t *o)
{
    memset(o, 0, sizeof *o);
    o->links = 10;
    o->dt = 0.01;
    o->substeps = 10;
    o->u_max = 20.0;
    o->joint_limit = 90.0 * DEG;
    o->v_shape = 0.15;
    o->k_theta = 0.2;
    o->turn_at = 30.0;
    o->turn_to = 45.0 * DEG;
    o->lift = 0.5;
    o->beta_max = 30.0 * DEG;
    snake_mjcf_default(&o->mj);
}

/* Scenario-dependent defaults for what the user did not set. */
static void scenario_defaults(opts_t *o)
{
    const int und = o->scenario == SC_UNDULATION;
    if (!o->set_duration) o->duration = und ? 70.0 : (o->scenario == SC_ROLLING ? 32.0 : 60.0);
    if (!o->set_servo) o->servo_step = !und;
    if (!o->set_kp) o->kp = und ? 20.0 : 100.0;
    if (!o->set_kd) o->kd = und ? 0.15 : 1.0;
    o->mj.anisotropic = und;
    if (!und) {
        const double mu = o->set_mu ? o->mu : 0.5;
        o->mj.mu_t = mu;
        o->mj.mu_n = mu;
    }
}

/* The options that take one number: where it goes, its range, a scale
 * (DEG for angles given in degrees) and the "given" flag it sets, if any. */
typedef struct {
    const char *name;
    size_t at;     /* offsetof(opts_t, ...) of the double */
    double lo, hi; /* accepted range, in the option's own unit */
    double scale;  /* stored = given * scale */
    long flag;     /* offsetof(opts_t, ...) of an int set to 1, or -1 */
} num_opt_t;

#define NUM(name, field, lo, hi, scale, flag)              \
    {                                                      \
        name, offsetof(opts_t, field), lo, hi, scale, flag \
    }
#define NOFLAG (-1L)
static const num_opt_t num_opts[] = {
    NUM("--duration", duration, 0.0, 1e6, 1.0, (long)offsetof(opts_t, set_duration)),
    NUM("--steer", steer, -0.9, 0.9, 1.0, NOFLAG),
    NUM("--twist", twist, -90.0, 90.0, DEG, NOFLAG),
    NUM("--v-shape", v_shape, 0.0, 10.0, 1.0, NOFLAG),
    NUM("--k-theta", k_theta, 0.0, 10.0, 1.0, NOFLAG),
    NUM("--turn-at", turn_at, 0.0, 1e6, 1.0, NOFLAG),
    NUM("--turn-to", turn_to, -180.0, 180.0, DEG, NOFLAG),
    NUM("--lift", lift, 0.0, 4.0, 1.0, NOFLAG),
    NUM("--beta", beta_max, 0.0, 80.0, DEG, NOFLAG),
    NUM("--mu", mu, 0.0, 10.0, 1.0, (long)offsetof(opts_t, set_mu)),
    NUM("--mu-t", mj.mu_t, 0.0, 10.0, 1.0, NOFLAG),
    NUM("--mu-n", mj.mu_n, 0.0, 10.0, 1.0, NOFLAG),
    NUM("--kp", kp, 0.0, 1e5, 1.0, (long)offsetof(opts_t, set_kp)),
    NUM("--kd", kd, 0.0, 1e4, 1.0, (long)offsetof(opts_t, set_kd)),
    NUM("--u-max", u_max, 1e-6, 1e5, 1.0, NOFLAG),
    NUM("--dt", dt, 1e-4, 0.1, 1.0, NOFLAG),
    NUM("--radius", mj.radius, 0.005, 0.09, 1.0, NOFLAG),
    NUM("--tolerance", mj.tolerance, 1e-12, 1e-2, 1.0, NOFLAG),
};
#undef NUM

/* A numeric option of the table: 1 if a is one (its value v stored), 0 if not. */
static int parse_num_opt(opts_t *o, const char *a, const char *v)
{
    size_t k;
    for (k = 0; k < sizeof num_opts / sizeof num_opts[0]; ++k) {
        const num_opt_t *n = &num_opts[k];
        if (strcmp(a, n->name) != 0) continue;
        if (v == NULL) die_args("%s needs a value", a);
        *(double *)(void *)((char *)o + n->at) = parse_num(a, v, n->lo, n->hi) * n->scale;
        if (n->flag >= 0) *(int *)(void *)((char *)o + n->flag) = 1;
        return 1;
    }
    return 0;
}

/* One of the options that are not plain numbers; v is its value (NULL if
 * none follows). Returns how many of v it used (0 or 1). */
static int parse_other_opt(opts_t *o, const char *a, const char *v)
{
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0) usage();
    if (strcmp(a, "--quiet") == 0) return o->quiet = 1, 0;
    if (strcmp(a, "--print-mjcf") == 0) return o->print_mjcf = 1, 0;
    if (strcmp(a, "--scenario") != 0 && strcmp(a, "--links") != 0 && strcmp(a, "--csv") != 0 &&
        strcmp(a, "--servo") != 0 && strcmp(a, "--substeps") != 0) {
        die_args("unknown option '%s'", a);
    }
    if (v == NULL) die_args("%s needs a value", a);
    if (strcmp(a, "--scenario") == 0) {
        o->have_scenario = 1;
        if (strcmp(v, "lateral-rolling") == 0)
            o->scenario = SC_ROLLING;
        else if (strcmp(v, "sidewinding") == 0)
            o->scenario = SC_SIDEWINDING;
        else if (strcmp(v, "lateral-undulation") == 0)
            o->scenario = SC_UNDULATION;
        else
            die_args("--scenario: unknown scenario '%s'", v);
    } else if (strcmp(a, "--links") == 0) {
        o->links = parse_int(a, v, 2, SNAKE_MAX_LINKS);
    } else if (strcmp(a, "--substeps") == 0) {
        o->substeps = parse_int(a, v, 1, 1000);
    } else if (strcmp(a, "--csv") == 0) {
        o->csv = v;
    } else {
        o->set_servo = 1;
        if (strcmp(v, "tick") == 0)
            o->servo_step = 0;
        else if (strcmp(v, "step") == 0)
            o->servo_step = 1;
        else
            die_args("--servo: 'tick' or 'step', not '%s'", v);
    }
    return 1;
}

static void parse_args(opts_t *o, int argc, char **argv)
{
    int i;
    defaults(o);
    for (i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const char *v = (i + 1 < argc) ? argv[i + 1] : NULL;
        if (parse_num_opt(o, a, v))
            ++i;
        else
            i += parse_other_opt(o, a, v);
    }
    if (!o->have_scenario) die_args("--scenario is required");
    scenario_defaults(o);
    o->mj.n_links = o->links;
}

/* ------------------------------------------------------------------ */

typedef struct {
    const mjModel *m;
    int n, nj;
    int body[SNAKE_MAX_LINKS];
    int yaw_q[SNAKE_MAX_JOINTS], yaw_v[SNAKE_MAX_JOINTS];
    int pitch_q[SNAKE_MAX_JOINTS], pitch_v[SNAKE_MAX_JOINTS];
    double link_yaw[SNAKE_MAX_LINKS]; /* unwrapped */
} robot_t;

static int robot_bind(robot_t *r, const mjModel *m, int n)
{
    int i;
    char name[32];
    r->m = m;
    r->n = n;
    r->nj = n - 1;
    for (i = 0; i < n; ++i) {
        snprintf(name, sizeof name, "link%d", i + 1);
        r->body[i] = mj_name2id(m, mjOBJ_BODY, name);
        if (r->body[i] < 0) return -1;
        r->link_yaw[i] = 0.0;
    }
    for (i = 0; i < r->nj; ++i) {
        int jy, jp;
        snprintf(name, sizeof name, "yaw%d", i + 1);
        jy = mj_name2id(m, mjOBJ_JOINT, name);
        snprintf(name, sizeof name, "pitch%d", i + 1);
        jp = mj_name2id(m, mjOBJ_JOINT, name);
        if (jy < 0 || jp < 0) return -1;
        r->yaw_q[i] = m->jnt_qposadr[jy];
        r->yaw_v[i] = m->jnt_dofadr[jy];
        r->pitch_q[i] = m->jnt_qposadr[jp];
        r->pitch_v[i] = m->jnt_dofadr[jp];
    }
    return 0;
}

/* Link yaw angles (continuous in time) and their mean: the heading. */
static double robot_heading(robot_t *r, const mjData *d)
{
    double sum = 0.0;
    int i;
    for (i = 0; i < r->n; ++i) {
        const mjtNum *R = d->xmat + 9 * r->body[i];
        const double a = atan2(R[3], R[0]);
        double delta = a - r->link_yaw[i];
        delta -= 2.0 * M_PI * floor((delta + M_PI) / (2.0 * M_PI));
        r->link_yaw[i] += delta;
        sum += r->link_yaw[i];
    }
    return sum / r->n;
}

static void robot_com(const robot_t *r, const mjData *d, double c[3])
{
    int i, k;
    for (k = 0; k < 3; ++k) c[k] = 0.0;
    for (i = 0; i < r->n; ++i) {
        for (k = 0; k < 3; ++k) c[k] += d->xipos[3 * r->body[i] + k] / r->n;
    }
}

/* The joint controller (15) of the firmware, both channels. */
static int apply_torques(const robot_t *r, mjData *d, const snake_jc_config_t *jc,
                         const float *yaw_ref, const float *pitch_ref)
{
    float q[SNAKE_MAX_JOINTS], qd[SNAKE_MAX_JOINTS], u[SNAKE_MAX_JOINTS];
    int i, pass;
    for (pass = 0; pass < 2; ++pass) {
        const int *qa = pass == 0 ? r->yaw_q : r->pitch_q, *va = pass == 0 ? r->yaw_v : r->pitch_v;
        for (i = 0; i < r->nj; ++i) {
            q[i] = (float)d->qpos[qa[i]];
            qd[i] = (float)d->qvel[va[i]];
        }
        if (snake_jc_torques(jc, (uint16_t)r->nj, pass == 0 ? yaw_ref : pitch_ref, q, qd, u) !=
            SNAKE_OK)
            return -1;
        for (i = 0; i < r->nj; ++i) d->qfrc_applied[va[i]] = u[i];
    }
    return 0;
}

static int state_ok(const mjModel *m, const mjData *d)
{
    int i;
    for (i = 0; i < m->nq; ++i)
        if (!isfinite(d->qpos[i])) return 0;
    for (i = 0; i < m->nv; ++i)
        if (!isfinite(d->qvel[i]) || fabs(d->qvel[i]) > 1e3) return 0;
    return d->warning[mjWARN_BADQACC].number == 0;
}

typedef struct {
    scenario_t sc;
    int n;
    float link;
    snake_mg3_t mg;
    snake_deform3_t deform;
    snake_roll3_t roll;
    opts_t *o;
} ctrl_t;

static ctrl_t ctrl; /* large: static, not on the stack */

static snake_status_t ctrl_init(ctrl_t *c, opts_t *o)
{
    snake_status_t st;
    c->o = o;
    c->sc = o->scenario;
    c->n = o->links;
    c->link = (float)(2.0 * o->mj.half_length);
    if (c->sc == SC_ROLLING) {
        snake_scp3_t scps[3];
        st = snake_roll3_default(&c->roll, c->link);
        c->roll.steer = (float)o->steer;
        c->roll.twist = (float)o->twist;
        if (st == SNAKE_OK) {
            st = snake_deform3_init(&c->deform, (uint16_t)c->n, c->link, (uint16_t)(c->n / 2), 1.0f,
                                    (float)o->joint_limit);
        }
        /* the gait's parameters (the steer among them) are checked here,
         * once, so a refused one is exit 2 and not a run of held references */
        if (st == SNAKE_OK)
            st = snake_gait3_rolling_scps(0.0f, (uint16_t)c->n, c->link, &c->roll, scps);
        return st;
    } else {
        snake_mg_config_t cfg;
        snake_gait3_t g3;
        st = snake_mg_config_default(&cfg, (uint16_t)c->n, c->link);
        cfg.v_shape = (float)o->v_shape;
        cfg.k_theta = c->sc == SC_UNDULATION ? (float)o->k_theta : 0.0f;
        cfg.joint_limit = (float)o->joint_limit;
        if (st == SNAKE_OK && c->sc == SC_UNDULATION) {
            snake_gait_t g;
            st = snake_gait_lateral_undulation(&g, c->link);
            if (st == SNAKE_OK) st = snake_gait3_from_planar(&g3, &g);
        } else if (st == SNAKE_OK) {
            st = snake_gait3_sidewinding(&g3, c->link, (float)o->lift, (float)o->beta_max);
        }
        if (st == SNAKE_OK) st = snake_mg3_init(&c->mg, &cfg, &g3);
        return st;
    }
}

static snake_status_t ctrl_tick(ctrl_t *c, double t, double heading, float *yaw_ref,
                                float *pitch_ref)
{
    const uint16_t nj = (uint16_t)(c->n - 1);
    if (c->sc == SC_ROLLING) {
        snake_scp3_t scps[3];
        snake_status_t st =
            snake_gait3_rolling_scps((float)t, (uint16_t)c->n, c->link, &c->roll, scps);
        if (st != SNAKE_OK) return st;
        return snake_deform3_step(&c->deform, scps, 3u, yaw_ref, pitch_ref, nj);
    } else {
        const double ref = (c->sc == SC_UNDULATION && t >= c->o->turn_at) ? c->o->turn_to : 0.0;
        return snake_mg3_step(&c->mg, (float)c->o->dt, (float)heading, (float)ref, yaw_ref,
                              pitch_ref, nj);
    }
}

/* ------------------------------------------------------------------ */

typedef struct {
    FILE *f;
    char *tmp;
    const char *final;
} out_t;

static int out_open(out_t *o, const char *path)
{
    int fd;
    o->f = NULL;
    o->final = path;
    o->tmp = NULL;
    if (path == NULL) return 0;
    o->tmp = malloc(strlen(path) + 16);
    if (o->tmp == NULL) return -1;
    sprintf(o->tmp, "%s.tmp.XXXXXX", path);
    fd = mkstemp(o->tmp);
    if (fd < 0) {
        free(o->tmp);
        o->tmp = NULL;
        return -1;
    }
    {
        /* mkstemp makes it 0600; the CSV gets what fopen would give it */
        const mode_t mask = umask(0);
        umask(mask);
        (void)fchmod(fd, (mode_t)0666 & ~mask);
    }
    o->f = fdopen(fd, "w");
    if (o->f == NULL) {
        close(fd);
        unlink(o->tmp);
        free(o->tmp);
        o->tmp = NULL;
        return -1;
    }
    return 0;
}

/* Success: flush and rename over the target (-1 if any write, the flush or
 * the rename failed). Failure: remove the temp and leave the target. */
static int out_close(out_t *o, int ok)
{
    int rc = 0;
    if (o->f == NULL) return 0;
    if (ferror(o->f)) rc = -1; /* a row that did not get out */
    if (fclose(o->f) != 0) rc = -1;
    o->f = NULL;
    if (ok && rc == 0 && rename(o->tmp, o->final) == 0) {
        free(o->tmp);
        return 0;
    }
    unlink(o->tmp);
    free(o->tmp);
    return ok ? -1 : 0;
}

static void csv_header(FILE *f, int n)
{
    int i;
    fprintf(f, "t,px,py,pz,heading");
    for (i = 1; i <= n; ++i) fprintf(f, ",x_%d,y_%d,z_%d", i, i, i);
    for (i = 1; i < n; ++i) fprintf(f, ",yaw_ref_%d", i);
    for (i = 1; i < n; ++i) fprintf(f, ",pitch_ref_%d", i);
    for (i = 1; i < n; ++i) fprintf(f, ",yaw_%d", i);
    for (i = 1; i < n; ++i) fprintf(f, ",pitch_%d", i);
    fprintf(f, ",roll_mid\n");
}

/* Roll of the middle link about its own axis: the angle of its z axis
 * from the vertical plane through the link (continuous via atan2 of the
 * frame's z row). */
static double mid_roll(const robot_t *r, const mjData *d)
{
    const mjtNum *R = d->xmat + 9 * r->body[r->n / 2];
    return atan2(R[7], R[8]); /* y and z axes' world-z components */
}

static void csv_row(FILE *f, const robot_t *r, const mjData *d, double t, double heading,
                    const float *yaw_ref, const float *pitch_ref)
{
    double c[3];
    int i;
    robot_com(r, d, c);
    fprintf(f, "%.4f,%.6f,%.6f,%.6f,%.6f", t, c[0], c[1], c[2], heading);
    for (i = 0; i < r->n; ++i) {
        const mjtNum *p = d->xipos + 3 * r->body[i];
        fprintf(f, ",%.5f,%.5f,%.5f", p[0], p[1], p[2]);
    }
    for (i = 0; i < r->nj; ++i) fprintf(f, ",%.5f", (double)yaw_ref[i]);
    for (i = 0; i < r->nj; ++i) fprintf(f, ",%.5f", (double)pitch_ref[i]);
    for (i = 0; i < r->nj; ++i) fprintf(f, ",%.5f", d->qpos[r->yaw_q[i]]);
    for (i = 0; i < r->nj; ++i) fprintf(f, ",%.5f", d->qpos[r->pitch_q[i]]);
    fprintf(f, ",%.5f\n", mid_roll(r, d));
}

static mjModel *load_model(const opts_t *o)
{
    char err[1024] = "";
    mjVFS vfs;
    mjModel *m;
    char *xml = snake_mjcf_build(&o->mj);
    if (xml == NULL) return NULL;
    mj_defaultVFS(&vfs);
    if (mj_addBufferVFS(&vfs, "snake3d.xml", xml, (int)strlen(xml)) != 0) {
        free(xml);
        mj_deleteVFS(&vfs);
        return NULL;
    }
    m = mj_loadXML("snake3d.xml", &vfs, err, (int)sizeof err);
    mj_deleteVFS(&vfs);
    free(xml);
    if (m == NULL) fprintf(stderr, "snakesim3d: MuJoCo: %s\n", err);
    return m;
}

/* What a run needs beside the options and the controller. */
typedef struct {
    mjModel *m;
    mjData *d;
    robot_t rob;
    snake_jc_config_t jc;
    out_t out;
    float yaw_ref[SNAKE_MAX_JOINTS], pitch_ref[SNAKE_MAX_JOINTS];
    double heading, c0[3], c1[3];
    double iters, wall, fw_wall; /* solver iterations; loop and firmware wall clock (s) */
    long ticks;
} run_t;

static double seconds_between(const struct timespec *a, const struct timespec *b)
{
    return (double)(b->tv_sec - a->tv_sec) + 1e-9 * (double)(b->tv_nsec - a->tv_nsec);
}

/* Gains, controller, model and output; an exit status (0 ready, or 2 / 4
 * after one line on stderr). --print-mjcf prints and returns -1 (exit 0). */
static int run_setup(run_t *r, opts_t *o)
{
    int i;
    r->jc.kp = (float)o->kp;
    r->jc.kd = (float)o->kd;
    r->jc.u_max = (float)o->u_max;
    if (snake_jc_config_check(&r->jc) != SNAKE_OK) die_args("invalid joint controller gains");
    o->mj.timestep = o->dt / o->substeps;
    if (ctrl_init(&ctrl, o) != SNAKE_OK) die_args("the controller rejected the configuration");
    if (o->print_mjcf) {
        char *xml = snake_mjcf_build(&o->mj);
        if (xml == NULL) {
            fprintf(stderr, "snakesim3d: could not build the MJCF model\n");
            return 2;
        }
        fputs(xml, stdout);
        free(xml);
        return -1;
    }
    r->m = load_model(o);
    if (r->m == NULL) return 2;
    r->d = mj_makeData(r->m);
    if (r->d == NULL || robot_bind(&r->rob, r->m, o->links) != 0) {
        fprintf(stderr, "snakesim3d: could not set up the MuJoCo model\n");
        return 2;
    }
    if (out_open(&r->out, o->csv) != 0) {
        fprintf(stderr, "snakesim3d: cannot open %s: %s\n", o->csv, strerror(errno));
        return 4;
    }
    if (r->out.f != NULL) csv_header(r->out.f, o->links);
    for (i = 0; i < SNAKE_MAX_JOINTS; ++i) r->yaw_ref[i] = r->pitch_ref[i] = 0.0f;
    return 0;
}

/* The closed loop; 0, or 3 after one line on stderr (divergence). */
static int run_loop(run_t *r, const opts_t *o)
{
    long k;
    int s;
    struct timespec w0, w1, f0, f1;
    mj_forward(r->m, r->d);
    robot_com(&r->rob, r->d, r->c0);
    r->ticks = (long)floor(o->duration / o->dt + 0.5);
    clock_gettime(CLOCK_MONOTONIC, &w0);
    for (k = 0; k <= r->ticks; ++k) {
        const double t = (double)k * o->dt;
        r->heading = robot_heading(&r->rob, r->d);
        if (r->out.f != NULL)
            csv_row(r->out.f, &r->rob, r->d, t, r->heading, r->yaw_ref, r->pitch_ref);
        if (k == r->ticks) break;
        clock_gettime(CLOCK_MONOTONIC, &f0);
        if (ctrl_tick(&ctrl, t, r->heading, r->yaw_ref, r->pitch_ref) != SNAKE_OK) {
            /* the firmware keeps its previous references: so do we */
        }
        clock_gettime(CLOCK_MONOTONIC, &f1);
        r->fw_wall += seconds_between(&f0, &f1);
        for (s = 0; s < o->substeps; ++s) {
            if ((s == 0 || o->servo_step) &&
                apply_torques(&r->rob, r->d, &r->jc, r->yaw_ref, r->pitch_ref) != 0) {
                break; /* a non-finite joint state: state_ok reports it */
            }
            mj_step(r->m, r->d);
            r->iters += r->d->solver_niter[0];
        }
        if (s < o->substeps || !state_ok(r->m, r->d)) {
            fprintf(stderr, "snakesim3d: the simulation diverged at t = %.3f s\n", t + o->dt);
            clock_gettime(CLOCK_MONOTONIC, &w1);
            r->wall = seconds_between(&w0, &w1);
            return 3;
        }
    }
    clock_gettime(CLOCK_MONOTONIC, &w1);
    r->wall = seconds_between(&w0, &w1);
    return 0;
}

static void run_summary(const run_t *r, const opts_t *o)
{
    const double steps = (double)r->ticks * o->substeps;
    printf("snakesim3d: %s N=%d %.1f s: displacement (%.3f, %.3f) m, heading %.2f deg; "
           "%.2f us/step, %.1fx real time, %.1f solver iterations/step, firmware %.1f us/tick "
           "(MuJoCo %s)\n",
           o->scenario == SC_ROLLING       ? "lateral-rolling"
           : o->scenario == SC_SIDEWINDING ? "sidewinding"
                                           : "lateral-undulation",
           o->links, o->duration, r->c1[0] - r->c0[0], r->c1[1] - r->c0[1], r->heading / DEG,
           steps > 0 ? 1e6 * r->wall / steps : 0.0, r->wall > 0 ? o->duration / r->wall : 0.0,
           steps > 0 ? r->iters / steps : 0.0,
           r->ticks > 0 ? 1e6 * r->fw_wall / (double)r->ticks : 0.0, mj_versionString());
}

int main(int argc, char **argv)
{
    static opts_t o;
    static run_t run; /* large: static, not on the stack */
    int rc;
    parse_args(&o, argc, argv);
    rc = run_setup(&run, &o);
    if (rc < 0) return 0; /* --print-mjcf */
    if (rc == 0) rc = run_loop(&run, &o);
    if (run.out.f != NULL && out_close(&run.out, rc == 0) != 0) {
        fprintf(stderr, "snakesim3d: cannot write %s\n", o.csv);
        rc = 4;
    }
    if (rc == 0) {
        robot_com(&run.rob, run.d, run.c1);
        if (!o.quiet) run_summary(&run, &o);
    }
    if (run.d != NULL) mj_deleteData(run.d);
    if (run.m != NULL) mj_deleteModel(run.m);
    return rc;
}
