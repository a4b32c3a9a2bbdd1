/* SPDX-License-Identifier: MIT
 * host_frames.c - the host twin of the demo image: the same scenario code
 * (apps/m4f_demo/demo_scenario.c) and the same firmware sources, built
 * with the host's cc, printing the same candump log lines on stdout.
 * tests/system/target/compare_frames.py decodes both logs with the DBC and
 * compares them frame for frame.
 *
 *   host_frames [--ticks K] [--links N] [--raw]     (defaults 300, 10)
 *
 * --raw prints the references' float bit patterns instead of frames, in the
 * same "raw k h1 h2 ..." format as the demo image's --raw.
 */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include "candump_fmt.h"
#include "demo_scenario.h"

typedef struct {
    uint32_t sec;
    uint32_t usec;
} host_clock_t;

static snake_status_t host_send(void *ctx, const snake_can_frame_t *frame)
{
    const host_clock_t *clk = (const host_clock_t *)ctx;
    char line[M4F_CANDUMP_LINE_MAX];
    size_t n = m4f_candump_format(line, sizeof line, clk->sec, clk->usec, "can0", frame);
    if (n == 0u || fwrite(line, 1u, n, stdout) != n) {
        return SNAKE_E_IO;
    }
    return SNAKE_OK;
}

static snake_status_t host_discard(void *ctx, const snake_can_frame_t *frame)
{
    (void)ctx;
    (void)frame;
    return SNAKE_OK;
}

/* The tick's references as float bit patterns: "raw k h1 h2 ...". */
static void put_raw_refs(long k, const float *phi, long n)
{
    long j;
    printf("raw %ld ", k);
    for (j = 0; j < n; j++) {
        uint32_t u;
        memcpy(&u, &phi[j], sizeof u);
        printf("%08lx ", (unsigned long)u);
    }
    printf("\n");
}

/* [--ticks K] [--links N] [--raw]; returns 0, or 2 after a usage message. */
static int parse_args(int argc, char **argv, long *ticks, long *links, int *raw)
{
    int i;
    for (i = 1; i < argc; i++) {
        if ((strcmp(argv[i], "--ticks") == 0 || strcmp(argv[i], "--links") == 0) && i + 1 < argc) {
            long v = strtol(argv[i + 1], NULL, 10);
            if (argv[i][2] == 't') {
                *ticks = v;
            } else {
                *links = v;
            }
            i++;
        } else if (strcmp(argv[i], "--raw") == 0) {
            *raw = 1;
        } else {
            fprintf(stderr, "usage: %s [--ticks K] [--links N] [--raw]\n", argv[0]);
            return 2;
        }
    }
    if (*ticks < 0 || *links < 2 || *links > SNAKE_MAX_LINKS) {
        fprintf(stderr, "host_frames: bad --ticks or --links\n");
        return 2;
    }
    return 0;
}

int main(int argc, char **argv)
{
    static demo_scenario_t demo;
    host_clock_t clk = {0u, 0u};
    snake_can_port_t port;
    long ticks = 300;
    long links = 10;
    long k;
    snake_status_t st;
    int failed = 0;
    int raw = 0;

    if (parse_args(argc, argv, &ticks, &links, &raw) != 0) {
        return 2;
    }
    st = demo_scenario_init(&demo, (uint16_t)links);
    if (st != SNAKE_OK) {
        fprintf(stderr, "host_frames: init failed: %s\n", snake_status_str(st));
        return 2;
    }
    port.ctx = &clk;
    port.send = raw ? host_discard : host_send;
    for (k = 1; k <= ticks; k++) {
        clk.sec = (uint32_t)(k / 100);
        clk.usec = (uint32_t)(k % 100) * 10000u;
        (void)demo_scenario_step(&demo);
        if (raw) {
            put_raw_refs(k, demo.phi_ref, links - 1);
        }
        if (demo_scenario_send(&demo, &port) != SNAKE_OK) {
            failed = 1;
        }
    }
    fprintf(stderr,
            "host_frames: N=%ld ticks=%ld frames=%lu dropped=%lu step_errors=%lu last_step=%s\n",
            links, ticks, (unsigned long)demo.tx.sent, (unsigned long)demo.tx.dropped,
            (unsigned long)demo.step_errors, snake_status_str(demo.last_step));
    return (failed || demo.step_errors != 0u) ? 1 : 0;
}
