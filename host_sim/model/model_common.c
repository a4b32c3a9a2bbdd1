/* SPDX-License-Identifier: MIT
 * model_common.c - helpers shared by the model's translation units: the
 * finite check and the array form of the friction law (the per-link law and
 * the sin/cos fill are inline in model_internal.h).
 */
#include "model_internal.h"

#include <math.h>
#include <stddef.h>

int snake_model__all_finite(const double *v, int n)
{
    int i;
    /* Summing 0*v keeps the loop branch free: NaN/inf make the sum NaN.
     * Four accumulators so that the adds do not form one long chain. */
    double a0 = 0.0, a1 = 0.0, a2 = 0.0, a3 = 0.0;
    for (i = 0; i + 3 < n; i += 4) {
        a0 += 0.0 * v[i];
        a1 += 0.0 * v[i + 1];
        a2 += 0.0 * v[i + 2];
        a3 += 0.0 * v[i + 3];
    }
    for (; i < n; i++) {
        a0 += 0.0 * v[i];
    }
    return (a0 + a1 + a2 + a3) == 0.0;
}

void snake_model__friction_law(const snake_model_params_t *p, const double *s, const double *c,
                               const double *dX, const double *dY, double *fx, double *fy)
{
    const snake_model__friction_coef_t fc = snake_model__friction_coef(p);
    int k;
    for (k = 0; k < p->n; k++) {
        snake_model__friction_link(&fc, s[k], c[k], dX[k], dY[k], &fx[k], &fy[k]);
    }
}
