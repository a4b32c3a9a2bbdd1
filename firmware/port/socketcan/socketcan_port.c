/* SPDX-License-Identifier: MIT
 * socketcan_port.c - snake_can_port_t on a Linux raw SocketCAN socket.
 */
#include "socketcan_port.h"

#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include <net/if.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <linux/can.h>
#include <linux/can/raw.h>

#ifndef PF_CAN
#define PF_CAN 29
#endif
#ifndef AF_CAN
#define AF_CAN PF_CAN
#endif

const char *snake_socketcan_errno_hint(int err)
{
    switch (err) {
    case EAFNOSUPPORT:
    case EPROTONOSUPPORT: return "this kernel has no CAN support (CONFIG_CAN)";
    case ENODEV:
    case ENXIO: return "no such CAN interface";
    case ENETDOWN: return "CAN interface is down (ip link set up IFACE)";
    case EPERM:
    case EACCES: return "not allowed to open a raw CAN socket";
    case ENAMETOOLONG: return "interface name too long";
    case ENOBUFS:
    case EAGAIN: return "CAN transmit queue full";
    default: return "CAN socket error";
    }
}

static void set_err(char *err, size_t errlen, const char *iface, int e)
{
    if (err != NULL && errlen > 0u) {
        snprintf(err, errlen, "socketcan: %s: %s (%s)", iface ? iface : "(null)",
                 snake_socketcan_errno_hint(e), strerror(e));
    }
}

snake_status_t snake_socketcan_open(snake_socketcan_t *s, const char *iface, int loopback,
                                    char *err, size_t errlen)
{
    struct sockaddr_can addr;
    struct ifreq ifr;
    int fd, flags, e;

    if (s == NULL || iface == NULL) {
        set_err(err, errlen, iface, EINVAL);
        return SNAKE_E_NULL;
    }
    if (iface[0] == '\0') {
        set_err(err, errlen, iface, EINVAL);
        return SNAKE_E_RANGE;
    }
    if (strlen(iface) >= sizeof ifr.ifr_name || strlen(iface) >= sizeof s->ifname) {
        set_err(err, errlen, iface, ENAMETOOLONG);
        return SNAKE_E_RANGE;
    }
    memset(s, 0, sizeof *s);
    s->fd = -1;
    fd = socket(PF_CAN, SOCK_RAW, CAN_RAW);
    if (fd < 0) {
        set_err(err, errlen, iface, errno);
        return SNAKE_E_IO;
    }
    memset(&ifr, 0, sizeof ifr);
    memcpy(ifr.ifr_name, iface, strlen(iface) + 1u);
    if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
        e = errno;
        close(fd);
        set_err(err, errlen, iface, e);
        return SNAKE_E_IO;
    }
    if (!loopback) {
        int off = 0;
        (void)setsockopt(fd, SOL_CAN_RAW, CAN_RAW_LOOPBACK, &off, sizeof off);
    }
    memset(&addr, 0, sizeof addr);
    addr.can_family = AF_CAN;
    addr.can_ifindex = ifr.ifr_ifindex;
    if (bind(fd, (struct sockaddr *)&addr, sizeof addr) < 0) {
        e = errno; /* ENODEV also when the interface is not a CAN device */
        close(fd);
        set_err(err, errlen, iface, e);
        return SNAKE_E_IO;
    }
    flags = fcntl(fd, F_GETFL, 0);
    if (flags < 0 || fcntl(fd, F_SETFL, flags | O_NONBLOCK) < 0) {
        e = errno;
        close(fd);
        set_err(err, errlen, iface, e);
        return SNAKE_E_IO;
    }
    s->fd = fd;
    s->ifindex = ifr.ifr_ifindex;
    memcpy(s->ifname, iface, strlen(iface) + 1u);
    return SNAKE_OK;
}

snake_can_port_t snake_socketcan_port(snake_socketcan_t *s)
{
    snake_can_port_t p;
    p.ctx = s;
    p.send = snake_socketcan_send;
    return p;
}

/* Write one frame of sz bytes; counts it as sent, dropped (queue full:
 * ENOBUFS/EAGAIN) or an error. */
static snake_status_t write_frame(snake_socketcan_t *s, const void *cf, size_t sz)
{
    ssize_t n;
    do {
        n = write(s->fd, cf, sz);
    } while (n < 0 && errno == EINTR);
    if (n == (ssize_t)sz) {
        s->sent++;
        return SNAKE_OK;
    }
    if (n < 0 && (errno == ENOBUFS || errno == EAGAIN || errno == EWOULDBLOCK)) {
        s->dropped++;
        s->last_errno = errno;
    } else {
        s->errors++;
        s->last_errno = (n < 0) ? errno : EIO;
    }
    return SNAKE_E_IO;
}

snake_status_t snake_socketcan_send(void *ctx, const snake_can_frame_t *frame)
{
    snake_socketcan_t *s = (snake_socketcan_t *)ctx;
    struct can_frame cf;

    if (s == NULL || frame == NULL) {
        return SNAKE_E_NULL;
    }
    if (frame->id > CAN_SFF_MASK || frame->dlc > SNAKE_CAN_MAX_DLC) {
        return SNAKE_E_RANGE;
    }
    if (s->fd < 0) {
        s->errors++;
        s->last_errno = EBADF;
        return SNAKE_E_IO;
    }
    memset(&cf, 0, sizeof cf);
    cf.can_id = frame->id;
    cf.can_dlc = frame->dlc;
    memcpy(cf.data, frame->data, frame->dlc);
    return write_frame(s, &cf, sizeof cf);
}

int snake_socketcan_recv(snake_socketcan_t *s, snake_can_frame_t *frame, int timeout_ms)
{
    struct can_frame cf;
    struct pollfd pfd;
    ssize_t n;
    int r;

    if (s == NULL || frame == NULL || s->fd < 0) {
        return -1;
    }
    for (;;) {
        pfd.fd = s->fd;
        pfd.events = POLLIN;
        pfd.revents = 0;
        r = poll(&pfd, 1, timeout_ms);
        if (r < 0 && errno == EINTR) {
            continue;
        }
        if (r <= 0) {
            return r < 0 ? -1 : 0;
        }
        n = read(s->fd, &cf, sizeof cf);
        if (n < 0 && (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK)) {
            continue;
        }
        if (n != (ssize_t)sizeof cf) {
            return -1;
        }
        if (cf.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) {
            continue;
        }
        frame->id = cf.can_id & CAN_SFF_MASK;
        frame->dlc = cf.can_dlc > SNAKE_CAN_MAX_DLC ? SNAKE_CAN_MAX_DLC : cf.can_dlc;
        memset(frame->data, 0, sizeof frame->data);
        memcpy(frame->data, cf.data, frame->dlc);
        return 1;
    }
}

void snake_socketcan_close(snake_socketcan_t *s)
{
    if (s != NULL && s->fd >= 0) {
        close(s->fd);
        s->fd = -1;
    }
}

snake_status_t snake_socketcan_bus_setup(snake_socketcan_t *s, int fd, int rcvbuf_bytes, char *err,
                                         size_t errlen)
{
    struct ifreq ifr;
    int on = 1;
    if (s == NULL) return SNAKE_E_NULL;
    if (s->fd < 0) {
        set_err(err, errlen, s->ifname, EBADF);
        return SNAKE_E_IO;
    }
    if (rcvbuf_bytes > 0) {
        (void)setsockopt(s->fd, SOL_SOCKET, SO_RCVBUF, &rcvbuf_bytes, sizeof rcvbuf_bytes);
    }
    if (!fd) return SNAKE_OK;
    if (setsockopt(s->fd, SOL_CAN_RAW, CAN_RAW_FD_FRAMES, &on, sizeof on) < 0) {
        set_err(err, errlen, s->ifname, errno);
        return SNAKE_E_IO;
    }
    memset(&ifr, 0, sizeof ifr);
    memcpy(ifr.ifr_name, s->ifname, strlen(s->ifname) + 1u);
    if (ioctl(s->fd, SIOCGIFMTU, &ifr) < 0 || ifr.ifr_mtu != (int)CANFD_MTU) {
        if (err != NULL && errlen > 0u) {
            snprintf(
                err, errlen,
                "socketcan: %s: not a CAN FD interface (MTU %d, want %d: ip link set %s mtu 72)",
                s->ifname, ifr.ifr_mtu, (int)CANFD_MTU, s->ifname);
        }
        return SNAKE_E_IO;
    }
    return SNAKE_OK;
}

static int fd_len_ok(uint8_t len)
{
    return len <= 8u || len == 12u || len == 16u || len == 20u || len == 24u || len == 32u ||
           len == 48u || len == 64u;
}

snake_status_t snake_socketcan_send_fd(snake_socketcan_t *s, const snake_canfd_frame_t *frame)
{
    struct canfd_frame cf;
    size_t sz;
    if (s == NULL || frame == NULL) return SNAKE_E_NULL;
    if (frame->id > CAN_SFF_MASK || !fd_len_ok(frame->len) ||
        (!(frame->flags & SNAKE_CANFD_FDF) && frame->len > 8u)) {
        return SNAKE_E_RANGE;
    }
    if (s->fd < 0) {
        s->errors++;
        s->last_errno = EBADF;
        return SNAKE_E_IO;
    }
    memset(&cf, 0, sizeof cf);
    cf.can_id = frame->id;
    cf.len = frame->len;
    if (frame->flags & SNAKE_CANFD_FDF) {
        cf.flags = (uint8_t)((frame->flags & SNAKE_CANFD_BRS) ? CANFD_BRS : 0);
        sz = CANFD_MTU;
    } else {
        sz = CAN_MTU; /* struct can_frame has the same head */
    }
    memcpy(cf.data, frame->data, frame->len);
    return write_frame(s, &cf, sz);
}

int snake_socketcan_recv_fd(snake_socketcan_t *s, snake_canfd_frame_t *frame, int timeout_ms)
{
    struct canfd_frame cf;
    struct pollfd pfd;
    ssize_t n;
    int r;
    if (s == NULL || frame == NULL || s->fd < 0) return -1;
    for (;;) {
        pfd.fd = s->fd;
        pfd.events = POLLIN;
        pfd.revents = 0;
        r = poll(&pfd, 1, timeout_ms);
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) return r < 0 ? -1 : 0;
        n = read(s->fd, &cf, sizeof cf);
        if (n < 0 && (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK)) continue;
        if (n != (ssize_t)CAN_MTU && n != (ssize_t)CANFD_MTU) return -1;
        if (cf.can_id & (CAN_EFF_FLAG | CAN_RTR_FLAG | CAN_ERR_FLAG)) continue;
        memset(frame, 0, sizeof *frame);
        frame->id = cf.can_id & CAN_SFF_MASK;
        frame->len = cf.len > SNAKE_CANFD_MAX_LEN ? SNAKE_CANFD_MAX_LEN : cf.len;
        if (n == (ssize_t)CANFD_MTU) {
            frame->flags =
                (uint8_t)(SNAKE_CANFD_FDF | ((cf.flags & CANFD_BRS) ? SNAKE_CANFD_BRS : 0u));
        } else if (frame->len > 8u) {
            frame->len = 8u;
        }
        memcpy(frame->data, cf.data, frame->len);
        return 1;
    }
}
