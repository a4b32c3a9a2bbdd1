/* SPDX-License-Identifier: MIT
 * status.h - the one status code every fallible firmware function returns.
 *
 * Functions never signal failure through a NaN, a magic value or a global:
 * they return one of these and leave their outputs untouched on failure
 * (unless the function's header says otherwise).
 */
#ifndef SNAKE_STATUS_H
#define SNAKE_STATUS_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    SNAKE_OK = 0,
    SNAKE_E_NULL = -1, /* a required pointer argument was NULL */
    SNAKE_E_NONFINITE =
        -2,                /* an input held NaN or an infinity, or a result would overflow to one */
    SNAKE_E_RANGE = -3,    /* a count, index or value outside its documented range */
    SNAKE_E_SINGULAR = -4, /* singular geometry: parallel, non-coincident tangents */
    SNAKE_E_FULL = -5,     /* a ring buffer has no free slot */
    SNAKE_E_EMPTY = -6, /* an operation needs data that is not there (e.g. a curve with < 2 SCPs) */
    SNAKE_E_NOT_FOUND = -7, /* a search found no solution (e.g. no joint point on the curve) */
    SNAKE_E_IO = -8         /* a port could not move data (CAN queue full, bus off, ...) */
} snake_status_t;

/* A short, constant, human-readable name for a status code ("SNAKE_E_FULL"). */
const char *snake_status_str(snake_status_t status);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_STATUS_H */
