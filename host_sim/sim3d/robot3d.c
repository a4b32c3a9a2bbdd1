/* SPDX-License-Identifier: MIT
 * robot3d.c - the MuJoCo robot of snakesim3d (robot3d.h).
 */
#include "robot3d.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "sim_const.h"

/* MuJoCo's callback has no context: the warnings in static storage (one
 * thread). */
static char warning[256], warning_out[256];
static long warnings;

static void keep_warning(const char *msg)
{
    snprintf(warning, sizeof warning, "%s", msg);
    ++warnings;
}

void snake3d_mujoco_quiet(void)
{
    mju_user_warning = keep_warning;
}

const char *snake3d_mujoco_warnings(long *count)
{
    memcpy(warning_out, warning, sizeof warning);
    if (count != NULL) *count = warnings;
    warning[0] = '\0';
    warnings = 0;
    return warning_out;
}

mjModel *snake3d_model_load(const snake_mjcf_params_t *p, char *err, size_t errlen)
{
    char mjerr[1024] = "";
    mjVFS vfs;
    mjModel *m;
    char *xml = snake_mjcf_build(p);
    if (xml == NULL) {
        snprintf(err, errlen, "could not build the MJCF model");
        return NULL;
    }
    mj_defaultVFS(&vfs);
    if (mj_addBufferVFS(&vfs, "snake3d.xml", xml, (int)strlen(xml)) != 0) {
        free(xml);
        mj_deleteVFS(&vfs);
        snprintf(err, errlen, "MuJoCo: could not hold the MJCF model");
        return NULL;
    }
    m = mj_loadXML("snake3d.xml", &vfs, mjerr, (int)sizeof mjerr);
    mj_deleteVFS(&vfs);
    free(xml);
    if (m == NULL) snprintf(err, errlen, "MuJoCo: %s", mjerr);
    return m;
}

int snake3d_robot_bind(snake3d_robot_t *r, const mjModel *m, int n)
{
    int i;
    char name[32];
    if (n < 2 || n > SNAKE_MAX_LINKS) return -1;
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

double snake3d_robot_heading(snake3d_robot_t *r, const mjData *d)
{
    double sum = 0.0;
    int i;
    for (i = 0; i < r->n; ++i) {
        const mjtNum *R = d->xmat + 9 * r->body[i];
        const double a = atan2(R[3], R[0]);
        double delta = a - r->link_yaw[i];
        delta -= 2.0 * SIM_PI * floor((delta + SIM_PI) / (2.0 * SIM_PI));
        r->link_yaw[i] += delta;
        sum += r->link_yaw[i];
    }
    return sum / r->n;
}

void snake3d_robot_com(const snake3d_robot_t *r, const mjData *d, double c[3])
{
    int i, k;
    for (k = 0; k < 3; ++k) c[k] = 0.0;
    for (i = 0; i < r->n; ++i) {
        for (k = 0; k < 3; ++k) c[k] += d->xipos[3 * r->body[i] + k] / r->n;
    }
}

double snake3d_robot_mid_roll(const snake3d_robot_t *r, const mjData *d)
{
    const mjtNum *R = d->xmat + 9 * r->body[r->n / 2];
    return atan2(R[7], R[8]); /* y and z axes' world-z components */
}

int snake3d_robot_torques(const snake3d_robot_t *r, mjData *d, const snake_jc_config_t *jc,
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

int snake3d_state_ok(const mjModel *m, const mjData *d)
{
    int i;
    for (i = 0; i < m->nq; ++i)
        if (!isfinite(d->qpos[i])) return 0;
    for (i = 0; i < m->nv; ++i)
        if (!isfinite(d->qvel[i]) || fabs(d->qvel[i]) > 1e3) return 0;
    return d->warning[mjWARN_BADQACC].number == 0;
}
