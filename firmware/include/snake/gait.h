/*
 * gait.h - gait segments (13)-(14) and the built-in gaits of Section V.
 *
 * A gait segment is j relative displacements Delta_k (in the frame of the
 * SCP they start from) and j curve angles alpha_k. Built-ins are given in
 * units of the link length, the paper's l; `scale` is that length in metres.
 */
#ifndef SNAKE_GAIT_H
#define SNAKE_GAIT_H

#include <stdint.h>
#include "snake/config.h"
#include "snake/geom.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    uint16_t n;                     /* j, 1 .. SNAKE_GAIT_MAX_SCPS */
    float dx[SNAKE_GAIT_MAX_SCPS];  /* metres */
    float dy[SNAKE_GAIT_MAX_SCPS];  /* metres */
    float alpha[SNAKE_GAIT_MAX_SCPS]; /* radians */
} snake_gait_t;

/* A user-defined gait segment: dx, dy in units of `scale` metres, alpha in
 * radians. Rejects NaN/inf, n out of range, scale <= 0, |alpha| >= pi/2
 * (a tangent that turns back), and a segment whose total displacement is zero
 * (the curve would never grow and the head would never advance). */
snake_status_t snake_gait_init(snake_gait_t *g, uint16_t n, const float *dx,
                               const float *dy, const float *alpha, float scale);

/* (16)-(17): lateral undulation. */
snake_status_t snake_gait_lateral_undulation(snake_gait_t *g, float scale);

/* (19)-(20): concertina, with the notes' correction of the typo in (19). */
snake_status_t snake_gait_concertina(snake_gait_t *g, float scale);

/* (21)-(22): the three time-varying SCPs of planar lateral rolling at time t
 * for a snake of n_links links of length link_length. */
snake_status_t snake_gait_rolling_scps(float t, uint16_t n_links, float link_length,
                                       snake_scp_t out[3]);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_GAIT_H */
