/* SPDX-License-Identifier: MIT
 * soak.c - the 24-hour soak, compressed: the closed loop of
 * snakesim (the firmware's motion generator and joint controller driving
 * the planar model, host_sim/snakesim/run.c: the same loop, called through
 * snake_sim_run with a per-tick observer) for a day of control ticks,
 * 8.64e6 at 100 Hz, per scenario:
 *
 *   undulation  lateral undulation (N = 10) with a heading schedule that
 *               keeps turning: the reference steps +45 deg every 60 s
 *               (wrapped to (-180, 180]), a full left circle every 8 legs
 *   concertina  concertina (N = 20), no heading control (the paper's)
 *
 * Checks (exit 1 with one line per failed check, else 0):
 *   - no refused tick (the controller returned SNAKE_OK every tick);
 *   - no non-finite value (the run loop stops on one: exit 3 of snakesim);
 *     the virtual snake's stored points and curve parameters finite;
 *   - heading tracked (undulation): at the end of every leg, the mean of
 *     wrap(theta_bar - theta_ref) over the leg's last 10 s is within
 *     HEADING_TOL_DEG;
 *   - bounded: |s_head| <= S_MAX and every stored virtual-snake coordinate
 *     (curve frame, rebased) <= COORD_MAX m, for the whole day (rebasing
 *     works), reported as the maxima seen;
 *   - resident memory flat: VmRSS after the run no larger than after the
 *     first RSS_WARMUP ticks (+ RSS_SLACK_KB for the kernel's page
 *     accounting); the peak (getrusage) is reported too.
 *
 * Prints one markdown table row per scenario on stdout (docs/soak.md).
 *
 *   soak [--ticks N] [--scenario undulation|concertina|both]
 *
 * Why tests/system/soak/: it is a pass/fail test of the whole closed loop
 * (in make test as a 1e6-tick variant), not a speed figure (bench/).
 */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <time.h>

#include "options.h"
#include "run.h"

#define LEG_S           60.0 /* heading schedule: one step per leg */
#define LEG_STEP_DEG    45.0
#define MEAN_WINDOW_S   10.0 /* heading check: mean over the leg's last 10 s */
#define HEADING_TOL_DEG 10.0
#define S_MAX           100.0 /* m: rebasing keeps the curve parameter small */
#define COORD_MAX       100.0 /* m: and the stored coordinates */
#define RSS_WARMUP      1000L /* ticks */
#define RSS_SLACK_KB    64L

typedef struct {
    int turning; /* heading schedule on */
    long leg_ticks, window_ticks;
    double err_sum; /* heading error sum over the current window */
    long legs;
    double max_leg_err; /* rad, worst 10-s mean at a leg's end */
    double max_s, max_coord, max_origin;
    long nonfinite; /* ticks with a non-finite stored value */
    long rss_warm_kb;
} soak_t;

static long vm_rss_kb(void)
{
    char line[256];
    long kb = -1;
    FILE *f = fopen("/proc/self/status", "r");
    if (f == NULL) return -1;
    while (fgets(line, sizeof line, f) != NULL) {
        if (strncmp(line, "VmRSS:", 6) == 0) kb = strtol(line + 6, NULL, 10);
    }
    fclose(f);
    return kb;
}

static long peak_rss_kb(void)
{
    struct rusage ru;
    return getrusage(RUSAGE_SELF, &ru) == 0 ? ru.ru_maxrss : -1;
}

/* The virtual snake's stored values: maxima, finiteness. */
static void watch_curve(soak_t *s, const snake_sim_run_t *r)
{
    snake_vec2_t org;
    const snake_vsnake_t *vs = snake_sim_ctrl_vsnake(&r->ctrl, &org);
    int i, bad = 0;
    if (vs == NULL) return;
    for (i = 0; i <= (int)vs->n_links; ++i) {
        const double x = fabs((double)vs->point[i].x), y = fabs((double)vs->point[i].y);
        const double sv = fabs((double)vs->s[i]);
        if (!isfinite(x) || !isfinite(y) || !isfinite(sv)) bad = 1;
        if (x > s->max_coord) s->max_coord = x;
        if (y > s->max_coord) s->max_coord = y;
        if (sv > s->max_s) s->max_s = sv;
    }
    if (fabs((double)org.x) > s->max_origin) s->max_origin = fabs((double)org.x);
    if (fabs((double)org.y) > s->max_origin) s->max_origin = fabs((double)org.y);
    s->nonfinite += bad;
}

/* After tick k: the heading window, the leg's end (next reference), the
 * curve's values, the warm RSS. */
static void after_tick(snake_sim_run_t *r, long k, void *user)
{
    soak_t *s = user;
    const long in_leg = (k % s->leg_ticks) + 1;
    if (s->turning) {
        const double th = snake_model_heading(&r->p, r->x);
        const double ref = r->opts.sched[0].ref;
        if (in_leg > s->leg_ticks - s->window_ticks) s->err_sum += snake_sim_wrap(th - ref);
        if (in_leg == s->leg_ticks) {
            const double mean = fabs(s->err_sum / (double)s->window_ticks);
            if (mean > s->max_leg_err) s->max_leg_err = mean;
            s->err_sum = 0.0;
            s->legs++;
            r->opts.sched[0].ref = snake_sim_wrap(ref + LEG_STEP_DEG * SNAKE_SIM_DEG);
        }
    }
    watch_curve(s, r);
    if (k + 1 == RSS_WARMUP) s->rss_warm_kb = vm_rss_kb();
}

static int fail_check(const char *name, const char *what)
{
    fprintf(stderr, "soak: %s: %s\n", name, what);
    return 1;
}

/* One scenario for `ticks` ticks; the table row on stdout; 0 if every
 * check held. */
static int soak_one(snake_sim_scenario_t sc, long ticks)
{
    static snake_sim_run_t r;
    static soak_t s;
    const char *name = sc == SNAKE_SC_UNDULATION ? "undulation" : "concertina";
    char err[512], what[256];
    struct timespec t0, t1;
    snake_status_t st;
    long rss_end;
    int bad = 0;

    memset(&r, 0, sizeof r);
    memset(&s, 0, sizeof s);
    (void)snake_sim_opts_default(&r.opts, sc);
    r.opts.quiet = 1;
    r.opts.duration = (double)ticks * r.opts.dt;
    s.turning = sc == SNAKE_SC_UNDULATION;
    r.opts.n_sched = 1; /* {0 s, 0 rad}, moved on by after_tick */
    r.opts.sched[0].t = 0.0;
    r.opts.sched[0].ref = 0.0;
    s.leg_ticks = (long)(LEG_S / r.opts.dt + 0.5);
    s.window_ticks = (long)(MEAN_WINDOW_S / r.opts.dt + 0.5);
    if (snake_sim_setup(&r, err, sizeof err) != SNAKE_OK) return fail_check(name, err);
    if (snake_sim_log_open(&r.log, &r.opts, err, sizeof err) != SNAKE_OK)
        return fail_check(name, err);
    r.after_tick = after_tick;
    r.hook_user = &s;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    st = snake_sim_run(&r, err, sizeof err);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    rss_end = vm_rss_kb();
    (void)snake_sim_log_close(&r.log, NULL, 0u);

    if (st != SNAKE_OK) bad |= fail_check(name, err);
    if (r.done != ticks) bad |= fail_check(name, "the run stopped early");
    if (r.ctrl_errors != 0) {
        snprintf(what, sizeof what, "the controller refused %ld of %ld ticks (last: %s)",
                 r.ctrl_errors, r.done, snake_status_str(r.last_ctrl_error));
        bad |= fail_check(name, what);
    }
    if (s.nonfinite != 0) bad |= fail_check(name, "non-finite virtual-snake values");
    if (s.turning && (s.legs == 0 || s.max_leg_err > HEADING_TOL_DEG * SNAKE_SIM_DEG)) {
        snprintf(what, sizeof what, "heading not tracked: worst 10-s mean error %.2f deg > %.0f",
                 s.max_leg_err / SNAKE_SIM_DEG, HEADING_TOL_DEG);
        bad |= fail_check(name, what);
    }
    if (s.max_s > S_MAX || s.max_coord > COORD_MAX)
        bad |= fail_check(name, "curve values unbounded");
    if (s.rss_warm_kb < 0 || rss_end < 0 || rss_end > s.rss_warm_kb + RSS_SLACK_KB) {
        snprintf(what, sizeof what, "resident memory grew: %ld kB after warm-up, %ld kB at the end",
                 s.rss_warm_kb, rss_end);
        bad |= fail_check(name, what);
    }
    printf("| %s | %ld | %.1f | %ld / %ld | %s | %ld | %.2f | %.3f | %.3f | %.1f | %ld | %ld | %ld "
           "| %s |\n",
           name, ticks, (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec),
           r.ctrl_errors, r.done, s.nonfinite == 0 && st == SNAKE_OK ? "none" : "YES", s.legs,
           s.max_leg_err / SNAKE_SIM_DEG, s.max_s, s.max_coord, s.max_origin, s.rss_warm_kb,
           rss_end, peak_rss_kb(), bad ? "FAIL" : "pass");
    fflush(stdout);
    return bad;
}

int main(int argc, char **argv)
{
    long ticks = 8640000L;
    const char *which = "both";
    int i, bad = 0;
    for (i = 1; i + 1 < argc; i += 2) {
        if (strcmp(argv[i], "--ticks") == 0)
            ticks = strtol(argv[i + 1], NULL, 10);
        else if (strcmp(argv[i], "--scenario") == 0)
            which = argv[i + 1];
        else
            break;
    }
    if (i != argc || ticks < RSS_WARMUP + 1 || ticks > 1000000000L ||
        (strcmp(which, "both") != 0 && strcmp(which, "undulation") != 0 &&
         strcmp(which, "concertina") != 0)) {
        fprintf(stderr,
                "soak: usage: soak [--ticks N >= %ld] [--scenario undulation|concertina|both]\n",
                RSS_WARMUP + 1);
        return 2;
    }
    printf("| scenario | ticks | wall (s) | refused | non-finite | legs | worst heading (deg) "
           "| max abs s_head (m) | max stored coord (m) | max abs origin (m) | VmRSS warm (kB) "
           "| VmRSS end (kB) | peak RSS (kB) | result |\n");
    printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    if (strcmp(which, "concertina") != 0) bad |= soak_one(SNAKE_SC_UNDULATION, ticks);
    if (strcmp(which, "undulation") != 0) bad |= soak_one(SNAKE_SC_CONCERTINA, ticks);
    return bad ? 1 : 0;
}
