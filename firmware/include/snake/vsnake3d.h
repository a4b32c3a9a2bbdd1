/* SPDX-License-Identifier: MIT
 * vsnake3d.h - the 3-D virtual snake: N links of one link length whose joint
 * points lie on the 3-D shape curve at chord = link length (the planar
 * search of vsnake.h generalised), and the joint references of a robot with
 * universal joints.
 *
 * Indexing as in vsnake.h: point[0] tail end, point[k] joint k, point[N]
 * head end; link i spans point[i-1] -> point[i]; joint i joins links i and
 * i+1.
 *
 * Joint kinematics (universal joint, yaw then pitch). Link i has a frame
 * R_i = [ex ey ez] with ex along the link. Joint i turns link i+1 against
 * link i by
 *
 *   R_{i+1} = R_i Rz(-yaw_i) Ry(pitch_i)
 *
 * so the head-side link's direction in link i's frame is
 * (cos p cos y, -cos p sin y, -sin p): yaw_i > 0 turns the head-side link
 * clockwise seen from its own z axis and pitch_i > 0 tilts it down, the
 * signs of the planar phi_i = theta_i - theta_{i+1} (in the plane,
 * yaw_i = phi_i and pitch_i = 0). The frame is carried along the chain by
 * these joints, never re-derived per link, so there are no frame flips:
 * only the anchor link's frame is set from the world, with ex along the
 * link and ez the component of the global vertical perpendicular to it.
 * The anchor is the link ending at the alignment's fixed point (the head
 * link for align_head, link `joint` for align_joint, link 1 for joint 0).
 * Both branches are regular while |yaw| < 90 deg and |pitch| < 90 deg.
 *
 * Joints off the curve get yaw = pitch = 0 and the links beyond them are
 * laid straight, as in the plane.
 */
#ifndef SNAKE_VSNAKE3D_H
#define SNAKE_VSNAKE3D_H

#include <stdint.h>
#include "snake/config.h"
#include "snake/curve3d.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    snake_vec3_t ex, ey, ez;
} snake_frame3_t;

typedef struct {
    uint16_t n_links;
    float link_length;
    float s[SNAKE_MAX_LINKS + 1];
    uint8_t inside[SNAKE_MAX_LINKS + 1];
    snake_vec3_t point[SNAKE_MAX_LINKS + 1];
    snake_frame3_t frame[SNAKE_MAX_LINKS]; /* frame[i-1] of link i */
    float yaw[SNAKE_MAX_JOINTS];
    float pitch[SNAKE_MAX_JOINTS];
} snake_vsnake3_t;

/* Align from the head at s_head backwards (as snake_vsnake_align_head). */
snake_status_t snake_vsnake3_align_head(const snake_curve3_t *c, uint16_t n_links,
                                        float link_length, float s_head, snake_vsnake3_t *out);

/* Align around point `joint` (0 .. N) fixed at s_joint (IV-F.2). */
snake_status_t snake_vsnake3_align_joint(const snake_curve3_t *c, uint16_t n_links,
                                         float link_length, uint16_t joint, float s_joint,
                                         snake_vsnake3_t *out);

/*
 * The nearest s beyond s_from in direction dir with |S(s) - centre| =
 * radius, where S(s_from) lies inside the sphere. Each segment is scanned in
 * 16 pieces; a piece whose Bezier hull lies inside the sphere is skipped
 * (it cannot hold a crossing), the others are sampled 8 times and the first
 * sign change is solved by bracketed Newton. An excursion out of the sphere
 * and back within 1/128 of a segment can be missed (sub-millimetre here).
 */
snake_status_t snake_vsnake3_chord_search(const snake_curve3_t *c, snake_vec3_t centre,
                                          float radius, float s_from, int dir, float *s_out);

/* The joint angles that turn frame a into the link direction `dir` (unit):
 * the forward (head-wards) decomposition above. Exposed for tests.
 * SNAKE_E_NULL; SNAKE_E_NONFINITE for a non-finite input or a dir whose
 * squared length in the frame overflows; yaw and pitch unchanged on failure. */
snake_status_t snake_joint3_from_dir(const snake_frame3_t *a, snake_vec3_t dir, float *yaw,
                                     float *pitch);

/* R_{i+1} from R_i and the joint angles (the forward kinematics); out may
 * be a. SNAKE_E_NULL; SNAKE_E_NONFINITE for a non-finite input or a result
 * that overflows (out unchanged). */
snake_status_t snake_joint3_apply(const snake_frame3_t *a, float yaw, float pitch,
                                  snake_frame3_t *out);

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_VSNAKE3D_H */
