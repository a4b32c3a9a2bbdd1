/* SPDX-License-Identifier: MIT */
/* Byte-stream reader shared by the libFuzzer targets: every value a target
 * needs is taken from the input; a finished input reads as zeros. Floats are
 * either one of a table of edge values (zero, signed zero, tiny, huge,
 * FLT_MAX, NaN, infinities, subnormal, the usual magnitudes) or raw bits. */
#ifndef FUZZ_UTIL_H
#define FUZZ_UTIL_H

#include <float.h>
#include <math.h>
#include <stddef.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
    const uint8_t *p;
    size_t n;
} fz_t;

static inline uint8_t fz_u8(fz_t *f)
{
    uint8_t v = 0;
    if (f->n > 0) {
        v = *f->p++;
        f->n--;
    }
    return v;
}

static inline uint16_t fz_u16(fz_t *f)
{
    uint16_t lo = fz_u8(f);
    return (uint16_t)(lo | (uint16_t)(fz_u8(f) << 8));
}

static inline uint32_t fz_u32(fz_t *f)
{
    uint32_t v = fz_u16(f);
    return v | ((uint32_t)fz_u16(f) << 16);
}

static inline float fz_float(fz_t *f)
{
    static const float table[24] = {0.0f,   -0.0f,   1.0f,        -1.0f,  0.5f,    0.01f,
                                    0.1f,   0.2f,    1e-3f,       2.0f,   3.2767f, -3.2768f,
                                    144.0f, 1e6f,    1e30f,       -1e30f, FLT_MAX, -FLT_MAX,
                                    1e-40f, FLT_MIN, 3.14159265f, 1e37f,  0.0f,    0.0f};
    const uint8_t tag = fz_u8(f);
    if (tag < 0xA0u) {
        float v = table[tag % 22u];
        if (tag >= 0x80u) v = (tag & 1u) ? NAN : ((tag & 2u) ? -INFINITY : INFINITY);
        return v;
    }
    {
        uint32_t bits = fz_u32(f);
        float v;
        memcpy(&v, &bits, sizeof v);
        return v;
    }
}

/* A float drawn from [lo, hi] by 16 bits (for values that should be sane). */
static inline float fz_range(fz_t *f, float lo, float hi)
{
    return lo + (hi - lo) * ((float)fz_u16(f) / 65535.0f);
}

/* Mostly a sane value from [lo, hi], one time in 16 an edge value or raw
 * bits (fz_float). */
static inline float fz_pick(fz_t *f, float lo, float hi)
{
    return (fz_u8(f) & 15u) ? fz_range(f, lo, hi) : fz_float(f);
}

static inline int fz_finite(float x)
{
    return isfinite(x) ? 1 : 0;
}

/* Every status a firmware call may return. */
static inline int fz_status_known(int st)
{
    return st <= 0 && st >= -8;
}

/* The session driver of the stateful targets: setup from the first bytes
 * (nothing more if it fails), then up to max_ops operations, one byte each:
 * the byte resetup runs setup again (FZ_NO_RESETUP: no byte does), any
 * other is op's, op(f, byte) (a target with one operation ignores it). */
#define FZ_NO_RESETUP (-1)
static inline void fz_drive(const uint8_t *data, size_t size, int max_ops, int resetup,
                            int (*setup)(fz_t *), void (*op)(fz_t *, uint8_t))
{
    fz_t f;
    int ops = 0;
    f.p = data;
    f.n = size;
    if (!setup(&f)) return;
    while (f.n > 0 && ops++ < max_ops) {
        const uint8_t b = fz_u8(&f);
        if ((int)b == resetup)
            (void)setup(&f);
        else
            op(&f, b);
    }
}

#define FZ_CHECK(cond)                                                                   \
    do {                                                                                 \
        if (!(cond)) {                                                                   \
            fprintf(stderr, "%s:%d: invariant failed: %s\n", __FILE__, __LINE__, #cond); \
            abort();                                                                     \
        }                                                                                \
    } while (0)

#endif
