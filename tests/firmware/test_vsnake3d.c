/* SPDX-License-Identifier: MIT */
/* The 3-D virtual snake (firmware/src/3d/vsnake3d.c): the chord search, both
 * alignments and the joint kinematics refusing each argument in turn with
 * the outputs unchanged; a snake reaching past the head end, a bend beyond
 * 90 degrees and a near-vertical link. */
#include <string.h>
#include "fw_test_util.h"
#include "fw_test_util3d.h"
#include "snake/vsnake3d.h"

void setUp(void)
{
}
void tearDown(void)
{
}

static snake_curve3_t c3;
static snake_vsnake3_t vs, vs_keep;

/* k SCPs along +x, 0.5 m apart, rising 0.1 m each, tangents 10 deg up. */
static void mk_ramp(int k)
{
    int i;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve3_init(&c3));
    for (i = 0; i < k; ++i) {
        const snake_scp3_t s = mk3(0.5f * (float)i, 0.0f, 0.1f * (float)i, 0.0f, DEG_F(10.0f));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve3_append(&c3, &s));
    }
}

/* The chord search: NULL pointers, a non-finite centre (each axis), radius
 * or start, a corrupted or one-SCP curve, radius <= 0, dir 0, a start
 * outside [0, s_max] or outside the sphere, and a sphere that holds the
 * rest of the curve (SNAKE_E_NOT_FOUND). s_out as it was. */
static void test_chord_search_refusals(void)
{
    static const struct {
        float cx, cy, cz, r, s;
        int dir, st;
    } bad[] = {{NAN, 0.0f, 0.0f, 0.3f, 0.0f, 1, SNAKE_E_NONFINITE},
               {0.0f, INFINITY, 0.0f, 0.3f, 0.0f, 1, SNAKE_E_NONFINITE},
               {0.0f, 0.0f, NAN, 0.3f, 0.0f, 1, SNAKE_E_NONFINITE},
               {0.0f, 0.0f, 0.0f, NAN, 0.0f, 1, SNAKE_E_NONFINITE},
               {0.0f, 0.0f, 0.0f, 0.3f, INFINITY, 1, SNAKE_E_NONFINITE},
               {0.0f, 0.0f, 0.0f, 0.0f, 0.0f, 1, SNAKE_E_RANGE},
               {0.0f, 0.0f, 0.0f, 0.3f, 0.0f, 0, SNAKE_E_RANGE},
               {0.0f, 0.0f, 0.0f, 0.3f, -0.5f, 1, SNAKE_E_RANGE},
               {0.0f, 0.0f, 0.0f, 0.3f, 3.5f, 1, SNAKE_E_RANGE},
               {5.0f, 0.0f, 0.0f, 0.3f, 0.0f, 1, SNAKE_E_RANGE},
               {0.0f, 0.0f, 0.0f, 10.0f, 0.0f, 1, SNAKE_E_NOT_FOUND},
               {0.0f, 0.0f, 0.0f, 0.3f, 0.0f, -1, SNAKE_E_NOT_FOUND}};
    const snake_vec3_t o = fw_v3(0.0f, 0.0f, 0.0f);
    float s_out = 42.0f;
    size_t i;
    mk_ramp(4);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_vsnake3_chord_search(NULL, o, 0.3f, 0.0f, 1, &s_out));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_vsnake3_chord_search(&c3, o, 0.3f, 0.0f, 1, NULL));
    for (i = 0; i < sizeof bad / sizeof bad[0]; ++i)
        TEST_ASSERT_EQUAL_INT(
            bad[i].st, snake_vsnake3_chord_search(&c3, fw_v3(bad[i].cx, bad[i].cy, bad[i].cz),
                                                  bad[i].r, bad[i].s, bad[i].dir, &s_out));
    c3.first = SNAKE_CURVE_CAPACITY;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_vsnake3_chord_search(&c3, o, 0.3f, 0.0f, 1, &s_out));
    TEST_ASSERT_EQUAL_FLOAT(42.0f, s_out);
}

/* From the head end (s = s_max) the search runs tail-wards into the last
 * segment; head-wards there is nothing left (SNAKE_E_NOT_FOUND). */
static void test_chord_search_from_the_head_end(void)
{
    snake_vec3_t p, q;
    float s_out = 42.0f;
    mk_ramp(4);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve3_eval(&c3, 3.0f, &p));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NOT_FOUND,
                          snake_vsnake3_chord_search(&c3, p, 0.3f, 3.0f, 1, &s_out));
    TEST_ASSERT_EQUAL_FLOAT(42.0f, s_out);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_vsnake3_chord_search(&c3, p, 0.3f, 3.0f, -1, &s_out));
    TEST_ASSERT_TRUE(s_out > 2.0f && s_out < 3.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve3_eval(&c3, s_out, &q));
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, 0.3f, d3(p, q));
}

/* Both alignments: NULL pointers, a non-finite link length or parameter, a
 * corrupted curve, a one-SCP curve with a bad link count (SNAKE_E_RANGE
 * before SNAKE_E_EMPTY), a link count outside 2..64, a link length <= 0, a
 * parameter outside [0, s_max], a joint beyond N. The snake as it was. */
static void test_alignment_refusals(void)
{
    static const struct {
        uint16_t n;
        float l, s;
        int st;
    } bad[] = {
        {10u, NAN, 1.0f, SNAKE_E_NONFINITE}, {10u, 0.2f, INFINITY, SNAKE_E_NONFINITE},
        {1u, 0.2f, 1.0f, SNAKE_E_RANGE},     {SNAKE_MAX_LINKS + 1u, 0.2f, 1.0f, SNAKE_E_RANGE},
        {10u, 0.0f, 1.0f, SNAKE_E_RANGE},    {10u, 0.2f, -0.1f, SNAKE_E_RANGE},
        {10u, 0.2f, 3.1f, SNAKE_E_RANGE}};
    size_t i;
    mk_ramp(4);
    memset(&vs, 0x3C, sizeof vs);
    memcpy(&vs_keep, &vs, sizeof vs);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_vsnake3_align_head(NULL, 10u, 0.2f, 1.0f, &vs));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_vsnake3_align_head(&c3, 10u, 0.2f, 1.0f, NULL));
    for (i = 0; i < sizeof bad / sizeof bad[0]; ++i) {
        TEST_ASSERT_EQUAL_INT(bad[i].st,
                              snake_vsnake3_align_head(&c3, bad[i].n, bad[i].l, bad[i].s, &vs));
        TEST_ASSERT_EQUAL_INT(
            bad[i].st, snake_vsnake3_align_joint(&c3, bad[i].n, bad[i].l, 1u, bad[i].s, &vs));
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_vsnake3_align_joint(&c3, 10u, 0.2f, 11u, 1.0f, &vs));
    c3.count = SNAKE_CURVE_CAPACITY + 1u;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_vsnake3_align_head(&c3, 10u, 0.2f, 1.0f, &vs));
    mk_ramp(1);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE, snake_vsnake3_align_head(&c3, 1u, 0.2f, 0.0f, &vs));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_EMPTY, snake_vsnake3_align_joint(&c3, 10u, 0.2f, 1u, 0.0f, &vs));
    TEST_ASSERT_EQUAL_MEMORY(&vs_keep, &vs, sizeof vs);
}

/* The joint kinematics: a NULL frame or output, a non-finite direction,
 * frame axis or angle, or finite axes whose rotation overflows, each
 * refused with the outputs unchanged. */
static void test_joint_kinematics_refusals(void)
{
    static const snake_frame3_t id = {{1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}};
    snake_frame3_t bad[3], out;
    float yaw = 42.0f, pitch = 43.0f;
    size_t i;
    memset(&out, 0x3C, sizeof out);
    bad[0] = bad[1] = bad[2] = id;
    bad[0].ex.y = NAN;
    bad[1].ey.z = INFINITY;
    bad[2].ez.x = NAN;
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_joint3_from_dir(NULL, id.ex, &yaw, &pitch));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_joint3_from_dir(&id, id.ex, NULL, &pitch));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_joint3_from_dir(&id, id.ex, &yaw, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE,
                          snake_joint3_from_dir(&id, fw_v3(0.0f, NAN, 0.0f), &yaw, &pitch));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_joint3_apply(NULL, 0.0f, 0.0f, &out));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NULL, snake_joint3_apply(&id, 0.0f, 0.0f, NULL));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_joint3_apply(&id, NAN, 0.0f, &out));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_joint3_apply(&id, 0.0f, INFINITY, &out));
    for (i = 0; i < 3; ++i) {
        TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE,
                              snake_joint3_from_dir(&bad[i], id.ex, &yaw, &pitch));
        TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_joint3_apply(&bad[i], 0.1f, 0.1f, &out));
    }
    /* finite axes whose rotation overflows in one axis of the result only:
     * ey (yaw 45 deg adds ex and ey) or ez (pitch 45 deg adds ex and ez) */
    bad[0] = bad[1] = id;
    bad[0].ex = bad[0].ey = fw_v3(3.0e38f, 0.0f, 0.0f);
    bad[1].ex = bad[1].ez = fw_v3(3.0e38f, 0.0f, 0.0f);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_joint3_apply(&bad[0], 0.785398f, 0.0f, &out));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NONFINITE, snake_joint3_apply(&bad[1], 0.0f, 0.785398f, &out));
    TEST_ASSERT_EQUAL_FLOAT(42.0f, yaw);
    TEST_ASSERT_EQUAL_FLOAT(43.0f, pitch);
    TEST_ASSERT_EACH_EQUAL_HEX8(0x3C, &out, sizeof out);
}

/* Every link one link length; the forward kinematics from link 1's frame
 * and the joint angles rebuild every point. */
static void assert_chain_consistent(uint16_t n, float L)
{
    snake_frame3_t f = vs.frame[0];
    snake_vec3_t p = vs.point[0];
    uint16_t k;
    for (k = 1; k <= n; ++k) {
        snake_vec3_t q;
        q.x = p.x + L * f.ex.x;
        q.y = p.y + L * f.ex.y;
        q.z = p.z + L * f.ex.z;
        TEST_ASSERT_FLOAT_WITHIN(1e-4f, 0.0f, d3(q, vs.point[k]));
        TEST_ASSERT_FLOAT_WITHIN(1e-5f, L, d3(vs.point[k], vs.point[k - 1u]));
        p = q;
        if (k < n)
            TEST_ASSERT_EQUAL_INT(SNAKE_OK,
                                  snake_joint3_apply(&f, vs.yaw[k - 1u], vs.pitch[k - 1u], &f));
    }
}

/* Aligned about joint 2 near the head end of a short curve, the head-side
 * links run off the end: the first point off the curve on the end
 * tangent's extension, one link from the last point on it, the links beyond
 * laid straight, their joints at yaw = pitch = 0, their s the curve's end. */
static void test_links_beyond_the_head_end(void)
{
    snake_vec3_t t, w;
    float kr;
    int k, k0 = 0;
    mk_ramp(3);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_vsnake3_align_joint(&c3, 8u, 0.2f, 2u, 1.6f, &vs));
    for (k = 8; k > 2; --k)
        if (!vs.inside[k]) k0 = k;
    TEST_ASSERT_TRUE(k0 > 2 && k0 < 8 && vs.inside[k0 - 1]);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_scp3_tangent(&c3.scp[2], &t));
    w.x = vs.point[k0].x - c3.scp[2].p.x;
    w.y = vs.point[k0].y - c3.scp[2].p.y;
    w.z = vs.point[k0].z - c3.scp[2].p.z;
    kr = w.x * t.x + w.y * t.y + w.z * t.z; /* w = kr t: on the ray ahead */
    TEST_ASSERT_TRUE(kr >= 0.0f);
    TEST_ASSERT_FLOAT_WITHIN(1e-5f, 0.0f, d3(w, fw_v3(kr * t.x, kr * t.y, kr * t.z)));
    for (k = k0; k <= 8; ++k) {
        TEST_ASSERT_EQUAL_UINT8(0u, vs.inside[k]);
        TEST_ASSERT_EQUAL_FLOAT(2.0f, vs.s[k]);
        if (k < 8) {
            TEST_ASSERT_EQUAL_FLOAT(0.0f, vs.yaw[k - 1]);
            TEST_ASSERT_EQUAL_FLOAT(0.0f, vs.pitch[k - 1]);
            TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.0f, d3(vs.frame[k].ex, vs.frame[k - 1].ex));
        }
    }
    assert_chain_consistent(8u, 0.2f);
}

static float dot3(snake_vec3_t a, snake_vec3_t b)
{
    return a.x * b.x + a.y * b.y + a.z * b.z;
}

/* A planar circle of radius 0.12 m (SCPs every 30 deg, two turns) under
 * links of 0.2 m: each link turns 113 deg against the next, so the joints
 * are solved on the backward branch (link i pointing against link i+1's
 * x axis); the forward kinematics still rebuild every point. A curve
 * 1.3e-7 rad off the vertical: the anchor frame takes its z axis from
 * ex x y, still orthonormal. */
static void test_bends_beyond_90_deg_and_a_vertical_link(void)
{
    snake_frame3_t *f;
    int i;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve3_init(&c3));
    for (i = 0; i <= 24; ++i) {
        const float a = DEG_F(30.0f * (float)i);
        const snake_scp3_t s = mk3(0.12f * sinf(a), 0.12f - 0.12f * cosf(a), 0.0f, a, 0.0f);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve3_append(&c3, &s));
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_vsnake3_align_head(&c3, 5u, 0.2f, 24.0f, &vs));
    for (i = 0; i <= 5; ++i) TEST_ASSERT_EQUAL_UINT8(1u, vs.inside[i]);
    TEST_ASSERT_TRUE(dot3(vs.frame[0].ex, vs.frame[1].ex) < 0.0f);
    assert_chain_consistent(5u, 0.2f);
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve3_init(&c3));
    for (i = 0; i < 3; ++i) {
        const snake_scp3_t s = mk3(0.0f, 0.0f, 0.5f * (float)i, 0.0f, 1.5707962f);
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve3_append(&c3, &s));
    }
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_vsnake3_align_head(&c3, 3u, 0.2f, 2.0f, &vs));
    f = &vs.frame[2];
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 1.0f, f->ex.z);
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.0f, dot3(f->ex, f->ez));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 0.0f, dot3(f->ey, f->ez));
    TEST_ASSERT_FLOAT_WITHIN(1e-6f, 1.0f, dot3(f->ez, f->ez));
    assert_chain_consistent(3u, 0.2f);
}

/* snake_joint3_from_dir inverts snake_joint3_apply inside |yaw|, |pitch| <
 * 90 deg; a one-SCP curve with 65 links is a bad link count first. */
static void test_joint_angles_round_trip(void)
{
    static const snake_frame3_t id = {{1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}, {0.0f, 0.0f, 1.0f}};
    static const float ang[3][2] = {{0.3f, -0.2f}, {-1.2f, 0.7f}, {0.0f, 1.4f}};
    size_t i;
    for (i = 0; i < 3; ++i) {
        snake_frame3_t o;
        float y, p;
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_joint3_apply(&id, ang[i][0], ang[i][1], &o));
        TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_joint3_from_dir(&id, o.ex, &y, &p));
        TEST_ASSERT_FLOAT_WITHIN(1e-5f, ang[i][0], y);
        TEST_ASSERT_FLOAT_WITHIN(1e-5f, ang[i][1], p);
    }
    mk_ramp(1);
    TEST_ASSERT_EQUAL_INT(SNAKE_E_RANGE,
                          snake_vsnake3_align_head(&c3, SNAKE_MAX_LINKS + 1u, 0.2f, 0.0f, &vs));
}

/* A segment arching 1.418 m above the centre of a sphere whose radius lies
 * between the apex's distance and the apex piece's hull (its last control
 * point 1/48 m beside the apex): that piece is not skipped but stays inside
 * the sphere, so it is sampled without a crossing; the search runs to the
 * end of the curve and finds nothing. */
static void test_chord_search_samples_a_piece_with_no_crossing(void)
{
    const snake_scp3_t a = mk3(0.0f, 0.0f, 0.0f, DEG_F(80.0f), 0.0f);
    const snake_scp3_t b = mk3(1.0f, 0.0f, 0.0f, DEG_F(-80.0f), 0.0f);
    snake_vec3_t apex;
    float s_out = 42.0f, r;
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve3_init(&c3));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve3_append(&c3, &a));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve3_append(&c3, &b));
    TEST_ASSERT_EQUAL_INT(SNAKE_OK, snake_curve3_eval(&c3, 0.5f, &apex));
    TEST_ASSERT_TRUE(apex.y > 1.41f && apex.y < 1.42f);
    r = sqrtf(apex.y * apex.y + (1.0f / 96.0f) * (1.0f / 96.0f));
    TEST_ASSERT_EQUAL_INT(SNAKE_E_NOT_FOUND, snake_vsnake3_chord_search(
                                                 &c3, fw_v3(0.5f, 0.0f, 0.0f), r, 0.0f, 1, &s_out));
    TEST_ASSERT_EQUAL_FLOAT(42.0f, s_out);
    /* a sphere 5 cm smaller is crossed before the apex */
    TEST_ASSERT_EQUAL_INT(
        SNAKE_OK, snake_vsnake3_chord_search(&c3, fw_v3(0.5f, 0.0f, 0.0f), 1.37f, 0.0f, 1, &s_out));
    TEST_ASSERT_TRUE(s_out > 0.0f && s_out < 0.5f);
}

int main(void)
{
    UNITY_BEGIN();
    RUN_TEST(test_chord_search_refusals);
    RUN_TEST(test_chord_search_from_the_head_end);
    RUN_TEST(test_chord_search_samples_a_piece_with_no_crossing);
    RUN_TEST(test_alignment_refusals);
    RUN_TEST(test_joint_kinematics_refusals);
    RUN_TEST(test_links_beyond_the_head_end);
    RUN_TEST(test_bends_beyond_90_deg_and_a_vertical_link);
    RUN_TEST(test_joint_angles_round_trip);
    return UNITY_END();
}
