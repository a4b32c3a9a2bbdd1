/*
 * options3d.c - snakesim3d's command line (options3d.h).
 */
#include "options3d.h"

#include <math.h>
#include <stdarg.h>
#include <string.h>

#include "snake/config.h"
#include "sim_const.h"
#include "sim_num.h"

#define DEG SIM_DEG

static const char *const scenario_names[SC3_COUNT] = {"lateral-undulation", "lateral-rolling",
                                                      "sidewinding"};

const char *snake3d_scenario_name(snake3d_scenario_t sc)
{
    return ((int)sc >= 0 && sc < SC3_COUNT) ? scenario_names[sc] : "?";
}

void snake3d_usage(FILE *f)
{
    fprintf(f,
            "usage: snakesim3d [--scenario NAME] [--duration S] [--links N] [--csv FILE] "
            "[options]\n"
            "scenarios: lateral-undulation (default; the planar Fig. 7 run in 3-D),\n"
            "           lateral-rolling, sidewinding (docs/sim3d.md)\n"
            "  --duration S          simulated time (default 70, 32, 60 s by scenario)\n"
            "  --links N             links, 2..%d (default 10)\n"
            "  --csv FILE            one row per control tick (columns: docs/sim3d.md)\n"
            "  --steer X             rolling: end amplitudes (1-X) tail, (1+X) head (default 0;\n"
            "                        the gait refuses an end angle 60 deg x (1+|X|) of 90 deg\n"
            "                        or more)\n"
            "  --twist DEG           rolling: phase of the head end ahead of the tail end "
            "(default 0)\n"
            "  --v-shape V           undulation/sidewinding: head speed along the curve, m/s "
            "(0.15)\n"
            "  --k-theta K           undulation: directional controller gain (0.2)\n"
            "  --turn-at T --turn-to DEG   undulation: heading reference DEG from T s (30 s, 45 "
            "deg)\n"
            "  --lift X --beta DEG   sidewinding: vertical wave amplitude (link lengths, 0.5),\n"
            "                        slope (30)\n"
            "  --mu X                isotropic Coulomb friction (rolling, sidewinding; default "
            "0.5)\n"
            "  --mu-t X --mu-n X     undulation: anisotropic friction along / across each link\n"
            "                        (0.1 / 1)\n"
            "  --kp X --kd X --u-max NM   joint controller (15) (undulation 20, 0.15; the others\n"
            "                        100, 1; 20 N m)\n"
            "  --servo tick|step     controller once per tick (held; undulation) or every\n"
            "                        physics step (the others)\n"
            "  --dt S --substeps K   control period (0.01) and physics steps per period (10)\n"
            "  --radius M            capsule radius (0.04)\n"
            "  --tolerance X         MuJoCo solver tolerance (1e-8)\n"
            "  --quiet               no summary on stdout\n"
            "  --print-mjcf          print the generated MJCF model and exit\n"
            "  --help, -h            this text\n"
            "Numbers and integers are decimal; an option's value may not start with \"--\"\n"
            "(write ./--name for such a file).\n"
            "Exit status: 0 done; 2 invalid arguments (or a configuration the firmware or\n"
            "MuJoCo refuses); 3 the simulation diverged; 4 an output (the CSV, or stdout)\n"
            "failed; 130 interrupted (SIGINT, SIGTERM). No CSV is left half-written.\n",
            SNAKE_MAX_LINKS);
}

/* The parser's state: where a message goes. */
typedef struct {
    snake3d_opts_t *o;
    char *err;
    size_t errlen;
} parser_t;

/* A usage error: the message, then a pointer to --help. Returns -1. */
static int fail(parser_t *ps, const char *fmt, ...)
{
    va_list ap;
    size_t len;
    va_start(ap, fmt);
    vsnprintf(ps->err, ps->errlen, fmt, ap);
    va_end(ap);
    len = strlen(ps->err);
    snprintf(ps->err + len, ps->errlen - len, " (see snakesim3d --help)");
    return -1;
}

static void defaults(snake3d_opts_t *o)
{
    memset(o, 0, sizeof *o);
    o->scenario = SC3_UNDULATION;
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
    o->mu = 0.5;
    snake_mjcf_default(&o->mj);
}

/* Scenario-dependent defaults for what the user did not set. */
static void scenario_defaults(snake3d_opts_t *o)
{
    const int und = o->scenario == SC3_UNDULATION;
    if (!o->set_duration) o->duration = und ? 70.0 : (o->scenario == SC3_ROLLING ? 32.0 : 60.0);
    if (!o->set_servo) o->servo_step = !und;
    if (!o->set_kp) o->kp = und ? 20.0 : 100.0;
    if (!o->set_kd) o->kd = und ? 0.15 : 1.0;
    o->mj.anisotropic = und;
    if (!und) {
        o->mj.mu_t = o->mu;
        o->mj.mu_n = o->mu;
    }
}

/* The options that take one number: where it goes, its range, a scale
 * (DEG for angles given in degrees) and the "given" flag it sets, if any. */
typedef struct {
    const char *name;
    size_t at;     /* offsetof(snake3d_opts_t, ...) of the double */
    double lo, hi; /* accepted range, in the option's own unit */
    double scale;  /* stored = given * scale */
    long flag;     /* offsetof(snake3d_opts_t, ...) of an int set to 1, or -1 */
} num_opt_t;

#define NUM(name, field, lo, hi, scale, flag)                      \
    {                                                              \
        name, offsetof(snake3d_opts_t, field), lo, hi, scale, flag \
    }
#define NOFLAG  (-1L)
#define FLAG(f) ((long)offsetof(snake3d_opts_t, f))
static const num_opt_t num_opts[] = {
    NUM("--duration", duration, 0.0, 1e6, 1.0, FLAG(set_duration)),
    NUM("--steer", steer, -0.9, 0.9, 1.0, NOFLAG),
    NUM("--twist", twist, -90.0, 90.0, DEG, NOFLAG),
    NUM("--v-shape", v_shape, 0.0, 10.0, 1.0, NOFLAG),
    NUM("--k-theta", k_theta, 0.0, 10.0, 1.0, NOFLAG),
    NUM("--turn-at", turn_at, 0.0, 1e6, 1.0, NOFLAG),
    NUM("--turn-to", turn_to, -180.0, 180.0, DEG, NOFLAG),
    NUM("--lift", lift, 0.0, 4.0, 1.0, NOFLAG),
    NUM("--beta", beta_max, 0.0, 80.0, DEG, NOFLAG),
    NUM("--mu", mu, 0.0, 10.0, 1.0, FLAG(set_mu)),
    NUM("--mu-t", mj.mu_t, 0.0, 10.0, 1.0, NOFLAG),
    NUM("--mu-n", mj.mu_n, 0.0, 10.0, 1.0, NOFLAG),
    NUM("--kp", kp, 0.0, 1e5, 1.0, FLAG(set_kp)),
    NUM("--kd", kd, 0.0, 1e4, 1.0, FLAG(set_kd)),
    NUM("--u-max", u_max, 1e-6, 1e5, 1.0, NOFLAG),
    NUM("--dt", dt, 1e-4, 0.1, 1.0, NOFLAG),
    NUM("--radius", mj.radius, 0.005, 0.09, 1.0, NOFLAG),
    NUM("--tolerance", mj.tolerance, 1e-12, 1e-2, 1.0, NOFLAG),
};
#undef NUM

/* A numeric option of the table: 1 if a is one (its value v stored), 0 if
 * not, -1 on an error. */
static int parse_num_opt(parser_t *ps, const char *a, const char *v)
{
    size_t k;
    for (k = 0; k < sizeof num_opts / sizeof num_opts[0]; ++k) {
        const num_opt_t *n = &num_opts[k];
        double x;
        if (strcmp(a, n->name) != 0) continue;
        if (v == NULL) return fail(ps, "%s needs a value", a);
        if (sim_parse_num(a, v, n->lo, n->hi, &x, ps->err, ps->errlen) != 0) return -1;
        *(double *)(void *)((char *)ps->o + n->at) = x * n->scale;
        if (n->flag >= 0) *(int *)(void *)((char *)ps->o + n->flag) = 1;
        return 1;
    }
    return 0;
}

static int parse_int_opt(parser_t *ps, const char *a, const char *v, long lo, long hi, int *out)
{
    long x;
    if (sim_parse_int(a, v, lo, hi, 0, &x, ps->err, ps->errlen) != 0) return -1;
    *out = (int)x;
    return 1;
}

/* One of the options that are not plain numbers; v is its value (NULL if
 * none follows). Returns how many of v it used (0 or 1), or -1. */
static int parse_other_opt(parser_t *ps, const char *a, const char *v)
{
    snake3d_opts_t *o = ps->o;
    int k;
    if (strcmp(a, "--quiet") == 0) return o->quiet = 1, 0;
    if (strcmp(a, "--print-mjcf") == 0) return o->print_mjcf = 1, 0;
    if (strcmp(a, "--scenario") != 0 && strcmp(a, "--links") != 0 && strcmp(a, "--csv") != 0 &&
        strcmp(a, "--servo") != 0 && strcmp(a, "--substeps") != 0) {
        return fail(ps, "unknown option '%s'", a);
    }
    if (v == NULL) return fail(ps, "%s needs a value", a);
    if (strcmp(a, "--links") == 0) return parse_int_opt(ps, a, v, 2, SNAKE_MAX_LINKS, &o->links);
    if (strcmp(a, "--substeps") == 0) return parse_int_opt(ps, a, v, 1, 1000, &o->substeps);
    if (strcmp(a, "--csv") == 0) return o->csv = v, 1;
    if (strcmp(a, "--scenario") == 0) {
        for (k = 0; k < SC3_COUNT; ++k) {
            if (strcmp(v, scenario_names[k]) == 0) return o->scenario = (snake3d_scenario_t)k, 1;
        }
        return fail(ps,
                    "unknown scenario '%s'; choose lateral-undulation, lateral-rolling or "
                    "sidewinding",
                    v);
    }
    o->set_servo = 1;
    if (strcmp(v, "tick") == 0) return o->servo_step = 0, 1;
    if (strcmp(v, "step") == 0) return o->servo_step = 1, 1;
    return fail(ps, "--servo: 'tick' or 'step', not '%s'", v);
}

/* 1 if s reads as an option, so it is not taken as a value. */
static int looks_like_option(const char *s)
{
    return strncmp(s, "--", 2) == 0 || strcmp(s, "-h") == 0;
}

/* 1 if a takes a value. */
static int takes_value(const char *a)
{
    static const char *const valued[] = {"--scenario", "--links", "--csv", "--servo", "--substeps"};
    size_t k;
    for (k = 0; k < sizeof num_opts / sizeof num_opts[0]; ++k)
        if (strcmp(a, num_opts[k].name) == 0) return 1;
    for (k = 0; k < sizeof valued / sizeof valued[0]; ++k)
        if (strcmp(a, valued[k]) == 0) return 1;
    return 0;
}

/* --help or -h as an argument of its own (not an option's value). */
static int wants_help(int argc, char **argv)
{
    int i;
    for (i = 1; i < argc; ++i) {
        if (strcmp(argv[i], "--help") == 0 || strcmp(argv[i], "-h") == 0) return 1;
        if (takes_value(argv[i])) ++i;
    }
    return 0;
}

/* Checks across options, after all are read. */
static int check_all(parser_t *ps)
{
    const snake3d_opts_t *o = ps->o;
    if (floor(o->duration / o->dt + 0.5) < 1.0) {
        return fail(ps, "--duration: %g s is less than one control period (--dt %g s)", o->duration,
                    o->dt);
    }
    return 0;
}

int snake3d_opts_parse(snake3d_opts_t *o, int argc, char **argv, char *err, size_t errlen)
{
    parser_t ps;
    int i, used;
    if (o == NULL || argv == NULL || err == NULL || errlen == 0u) return -1;
    ps.o = o;
    ps.err = err;
    ps.errlen = errlen;
    err[0] = '\0';
    defaults(o);
    if (wants_help(argc, argv)) return o->help = 1, 0;
    for (i = 1; i < argc; ++i) {
        const char *a = argv[i];
        const char *v = (i + 1 < argc) ? argv[i + 1] : NULL;
        if (v != NULL && takes_value(a) && looks_like_option(v))
            return fail(&ps, "%s needs a value, got the option '%s'", a, v);
        used = parse_num_opt(&ps, a, v);
        if (used == 0) used = parse_other_opt(&ps, a, v);
        if (used < 0) return -1;
        i += used;
    }
    scenario_defaults(o);
    o->mj.n_links = o->links;
    return check_all(&ps);
}
