/* SPDX-License-Identifier: MIT
 * gait.h - gait segments (13)-(14) and the built-in gaits of Section V.
 *
 * A gait segment is j relative displacements Delta_k (in the frame of the
 * SCP they start from) and j curve angles alpha_k. Built-ins are given in
 * units of the link length, the paper's l; `scale` is that length in metres.
 *
 * Also the serpenoid baseline every comparison uses (the "common approach"
 * of the paper's Remarks 1-2), which needs no curve at all.
 */
#ifndef SNAKE_GAIT_H
#define SNAKE_GAIT_H

#include <stdint.h>
#include "snake/config.h"
#include "snake/geom.h"
#include "snake/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    uint16_t n;                       /* j, 1 .. SNAKE_GAIT_MAX_SCPS */
    float dx[SNAKE_GAIT_MAX_SCPS];    /* metres */
    float dy[SNAKE_GAIT_MAX_SCPS];    /* metres */
    float alpha[SNAKE_GAIT_MAX_SCPS]; /* radians */
} snake_gait_t;

/* A user-defined gait segment: dx, dy in units of `scale` metres, alpha in
 * radians. Rejects NaN/inf, n out of range, scale <= 0, |alpha| >= pi/2
 * (a tangent that turns back), and a segment whose total displacement is zero
 * (the curve would never grow and the head would never advance). */
snake_status_t snake_gait_init(snake_gait_t *g, uint16_t n, const float *dx, const float *dy,
                               const float *alpha, float scale);

/* (16)-(17): lateral undulation. */
snake_status_t snake_gait_lateral_undulation(snake_gait_t *g, float scale);

/* (19)-(20): concertina, with the notes' correction of the typo in (19). */
snake_status_t snake_gait_concertina(snake_gait_t *g, float scale);

/* (21)-(22): the three time-varying SCPs of planar lateral rolling at time t
 * for a snake of n_links links of length link_length. SNAKE_E_NONFINITE for
 * NaN/inf t or link_length, and for a body n_links link_length (or 2
 * link_length) beyond float; out untouched on failure. */
snake_status_t snake_gait_rolling_scps(float t, uint16_t n_links, float link_length,
                                       snake_scp_t out[3]);

/*
 * The serpenoid reference (Remarks 1-2): for joint i = 1 .. n (array index
 * i - 1, joint i between links i and i + 1, phi_i = theta_i - theta_{i+1}),
 *
 *     phi_ref_i(t) = alpha sin(omega t + (i - 1) delta) + offset,
 *
 * clamped to [-limit, limit]. Link 1 is the tail, link N the head, joint i
 * joins links i and i + 1. A point of constant phase has i falling as t
 * grows, so for omega, delta > 0 the body wave travels from the head to the
 * tail (joint 1) and the snake moves forward, head first. offset is the
 * heading offset phi_0: a negative offset bends every joint to the left (CCW).
 *   alpha  rad, amplitude, 0 .. pi
 *   omega  rad/s, angular frequency, any finite value
 *   delta  rad, phase shift between neighbouring joints, -pi .. pi
 *   offset rad, heading offset, -pi .. pi
 *   limit  rad, joint reference limit, (0, pi]
 */
typedef struct {
    float alpha;
    float omega;
    float delta;
    float offset;
    float limit;
} snake_serpenoid_t;

/* SNAKE_E_NULL; SNAKE_E_NONFINITE for a NaN/inf parameter; SNAKE_E_RANGE for
 * a parameter outside the ranges above. s untouched on failure. */
snake_status_t snake_serpenoid_init(snake_serpenoid_t *s, float alpha, float omega, float delta,
                                    float offset, float limit);

/* A new heading offset (rad, -pi .. pi), e.g. from a heading controller each
 * tick. Same errors as init; s untouched on failure. */
snake_status_t snake_serpenoid_set_offset(snake_serpenoid_t *s, float offset);

/* phi_ref[0 .. n_joints-1] (rad) at time t (s). SNAKE_E_NULL;
 * SNAKE_E_NONFINITE for a NaN/inf t or omega * t; SNAKE_E_RANGE for n_joints
 * outside 1 .. SNAKE_MAX_JOINTS or a corrupted s (parameters outside their
 * ranges). phi_ref untouched on failure; on success every value is finite
 * and within +-limit. */
snake_status_t snake_serpenoid_refs(const snake_serpenoid_t *s, float t, uint16_t n_joints,
                                    float *phi_ref);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_GAIT_H */
