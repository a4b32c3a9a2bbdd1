/* SPDX-License-Identifier: MIT
 * semihost.h - the few Arm semihosting calls the target programs need
 * (console output, the command line, exit with a status). Under QEMU with
 * -semihosting-config enable=on,target=native they reach the host process's
 * stdout/stderr and exit status. On a board without a debugger attached a
 * BKPT would fault: these are for the emulator and for a debug probe only.
 *
 * No libc is used: nothing here pulls newlib's stdio (and so its malloc) in.
 */
#ifndef SNAKE_M4F_SEMIHOST_H
#define SNAKE_M4F_SEMIHOST_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Open the host console (":tt") for writing; called by the helpers below on
 * first use. */
void m4f_sh_init(void);

/* Write len bytes to the host's stdout (fd 1) or stderr (fd 2). */
void m4f_sh_write(int fd, const char *buf, size_t len);

/* Write a NUL-terminated string to fd 1 or 2. */
void m4f_sh_puts(int fd, const char *s);

/* Unsigned decimal and a signed decimal, no padding. */
void m4f_sh_put_u32(int fd, uint32_t v);
void m4f_sh_put_i32(int fd, int32_t v);

/* The command line QEMU passes (-semihosting-config ...,arg=...): the
 * words after the program name, NUL-terminated in buf. Returns 0 on success,
 * -1 if the host gave none. */
int m4f_sh_cmdline(char *buf, size_t cap);

/* Words of such a command line (separated by spaces): 1 if `name` (e.g.
 * "--bench") is one of them, else 0; and the decimal word after `name`
 * ("--ticks 3000") into *v: 0, or -1 with *v untouched if `name` is absent
 * or not followed by a number in 1 .. 999999999. */
int m4f_sh_has_word(const char *cl, const char *name);
int m4f_sh_word_u32(const char *cl, const char *name, uint32_t *v);

/* End the program (QEMU exits with this status). */
void m4f_sh_exit(int status) __attribute__((noreturn));

#ifdef __cplusplus
}
#endif

#endif /* SNAKE_M4F_SEMIHOST_H */
