/* SPDX-License-Identifier: MIT
 * semihost.c - Arm semihosting calls (BKPT 0xAB in Thumb state, operation
 * number in r0, argument block pointer in r1, result in r0).
 */
#include "semihost.h"

#define SYS_OPEN                     0x01u
#define SYS_WRITE                    0x05u
#define SYS_GET_CMDLINE              0x15u
#define SYS_EXIT                     0x18u
#define SYS_EXIT_EXTENDED            0x20u
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u

static int32_t sh_call(uint32_t op, void *arg)
{
    register uint32_t r0 __asm__("r0") = op;
    register void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return (int32_t)r0;
}

static int32_t sh_fd[3] = {-1, -1, -1};

static int32_t sh_open_tt(uint32_t mode)
{
    static const char tt[] = ":tt";
    uint32_t block[3];
    block[0] = (uint32_t)(uintptr_t)tt;
    block[1] = mode; /* 4 = "w" (stdout), 8 = "a" (stderr) */
    block[2] = sizeof tt - 1u;
    return sh_call(SYS_OPEN, block);
}

void m4f_sh_init(void)
{
    if (sh_fd[1] < 0) {
        sh_fd[1] = sh_open_tt(4u);
    }
    if (sh_fd[2] < 0) {
        sh_fd[2] = sh_open_tt(8u);
    }
}

void m4f_sh_write(int fd, const char *buf, size_t len)
{
    uint32_t block[3];
    if (fd != 1 && fd != 2) {
        fd = 2;
    }
    m4f_sh_init();
    if (sh_fd[fd] < 0 || len == 0u) {
        return;
    }
    block[0] = (uint32_t)sh_fd[fd];
    block[1] = (uint32_t)(uintptr_t)buf;
    block[2] = (uint32_t)len;
    (void)sh_call(SYS_WRITE, block);
}

void m4f_sh_puts(int fd, const char *s)
{
    size_t n = 0;
    while (s[n] != '\0') {
        n++;
    }
    m4f_sh_write(fd, s, n);
}

void m4f_sh_put_u32(int fd, uint32_t v)
{
    char buf[11];
    size_t i = sizeof buf;
    do {
        buf[--i] = (char)('0' + (v % 10u));
        v /= 10u;
    } while (v != 0u);
    m4f_sh_write(fd, &buf[i], sizeof buf - i);
}

void m4f_sh_put_i32(int fd, int32_t v)
{
    if (v < 0) {
        m4f_sh_write(fd, "-", 1u);
        m4f_sh_put_u32(fd, 0u - (uint32_t)v);
    } else {
        m4f_sh_put_u32(fd, (uint32_t)v);
    }
}

int m4f_sh_cmdline(char *buf, size_t cap)
{
    uint32_t block[2];
    size_t i = 0;
    size_t j = 0;
    if (cap == 0u) {
        return -1;
    }
    block[0] = (uint32_t)(uintptr_t)buf;
    block[1] = (uint32_t)(cap - 1u);
    if (sh_call(SYS_GET_CMDLINE, block) != 0) {
        buf[0] = '\0';
        return -1;
    }
    buf[block[1] < cap ? block[1] : cap - 1u] = '\0';
    /* Drop the first word (the program name QEMU puts there). */
    while (buf[i] != '\0' && buf[i] != ' ') {
        i++;
    }
    while (buf[i] == ' ') {
        i++;
    }
    while (buf[i] != '\0') {
        buf[j++] = buf[i++];
    }
    buf[j] = '\0';
    return 0;
}

/* The word starting at *p (spaces skipped): its length, *p moved to it. */
static size_t word_at(const char **p)
{
    size_t n = 0u;
    while (**p == ' ') {
        (*p)++;
    }
    while ((*p)[n] != '\0' && (*p)[n] != ' ') {
        n++;
    }
    return n;
}

static int word_is(const char *w, size_t n, const char *name)
{
    size_t i;
    for (i = 0u; i < n; i++) {
        if (name[i] != w[i]) {
            return 0;
        }
    }
    return name[n] == '\0';
}

/* The word after `name`, or NULL. */
static const char *after(const char *cl, const char *name, size_t *len)
{
    const char *p = cl;
    size_t n;
    while ((n = word_at(&p)) > 0u) {
        const int hit = word_is(p, n, name);
        p += n;
        if (hit) {
            *len = word_at(&p);
            return p;
        }
    }
    return (const char *)0;
}

int m4f_sh_has_word(const char *cl, const char *name)
{
    const char *p = cl;
    size_t n;
    while ((n = word_at(&p)) > 0u) {
        if (word_is(p, n, name)) {
            return 1;
        }
        p += n;
    }
    return 0;
}

int m4f_sh_word_u32(const char *cl, const char *name, uint32_t *v)
{
    size_t n = 0u, i;
    uint32_t x = 0u;
    const char *w = after(cl, name, &n);
    if (w == (const char *)0 || n == 0u || n > 9u) {
        return -1;
    }
    for (i = 0u; i < n; i++) {
        if (w[i] < '0' || w[i] > '9') {
            return -1;
        }
        x = 10u * x + (uint32_t)(w[i] - '0');
    }
    if (x == 0u) {
        return -1;
    }
    *v = x;
    return 0;
}

void m4f_sh_exit(int status)
{
    uint32_t block[2];
    block[0] = ADP_STOPPED_APPLICATION_EXIT;
    block[1] = (uint32_t)status;
    /* SYS_EXIT_EXTENDED carries the status on A32/T32; QEMU implements it. */
    (void)sh_call(SYS_EXIT_EXTENDED, block);
    /* A host without the extension: plain SYS_EXIT (success/failure only). */
    (void)sh_call(SYS_EXIT,
                  (void *)(uintptr_t)(status == 0 ? ADP_STOPPED_APPLICATION_EXIT : 0x20023u));
    for (;;) {
        __asm__ volatile("wfi");
    }
}
