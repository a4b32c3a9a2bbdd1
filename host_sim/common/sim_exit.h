/* SPDX-License-Identifier: MIT
 * sim_exit.h - the exit status of every host program (snakesim, snakectl,
 * snakesim3d). A program that fails prints one line on stderr, "PROG:
 * what went wrong", even with --quiet, and never leaves a half-written
 * output file (sim_out.h).
 */
#ifndef SIM_EXIT_H
#define SIM_EXIT_H

enum {
    SIM_EXIT_DONE = 0,         /* the run is done, every output written */
    SIM_EXIT_ARGS = 2,         /* invalid arguments (or an unreadable input file) */
    SIM_EXIT_DIVERGED = 3,     /* the simulated state diverged (NaN/inf): the run stopped */
    SIM_EXIT_IO = 4,           /* an output file or the CAN interface failed */
    SIM_EXIT_REFUSED = 5,      /* the controller refused more ticks than allowed */
    SIM_EXIT_BUS = 6,          /* the other side's frames did not come in time */
    SIM_EXIT_INTERRUPTED = 130 /* SIGINT or SIGTERM (sim_out_catch_signals) */
};

#endif /* SIM_EXIT_H */
