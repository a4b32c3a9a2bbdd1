/* SPDX-License-Identifier: MIT
 * env_obstacles.c - the obstacle file of --obstacles (read: every row
 * checked, one line naming the file and line for a bad one) and of
 * --obstacles-out (written through sim_out, docs/simulator.md).
 */
#include <errno.h>
#include <fcntl.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "env_internal.h"
#include "sim_num.h"
#include "sim_out.h"

/* Exactly k comma-separated plain decimal numbers (host_sim/common's
 * sim_parse_num; blanks around each allowed) in line, into v: coordinates
 * within SNAKE_WORLD_MAX_COORD, the last (r) in [0, SNAKE_WORLD_MAX_RADIUS]. */
static int parse_row(char *line, int k, double *v)
{
    char *p = line;
    int i;
    for (i = 0; i < k; ++i) {
        char *end = strchr(p, ','), *a = p, *b, keep;
        const double lo = i + 1 < k ? -SNAKE_WORLD_MAX_COORD : 0.0;
        const double hi = i + 1 < k ? SNAKE_WORLD_MAX_COORD : SNAKE_WORLD_MAX_RADIUS;
        int ok;
        if ((end == NULL) != (i + 1 == k)) return 0;
        b = end != NULL ? end : p + strlen(p);
        while (a < b && (*a == ' ' || *a == '\t')) a++;
        while (b > a && (b[-1] == ' ' || b[-1] == '\t')) b--;
        keep = *b;
        *b = '\0';
        ok = sim_parse_num("obstacle", a, lo, hi, &v[i], NULL, 0u) == 0;
        *b = keep;
        if (!ok) return 0;
        if (end != NULL) p = end + 1;
    }
    return 1;
}

static void chomp(char *s)
{
    size_t n = strlen(s);
    while (n > 0u && (s[n - 1] == '\n' || s[n - 1] == '\r' || s[n - 1] == ' ')) s[--n] = '\0';
}

/* The row's obstacle, checked against the start body; 0 with the message
 * in err if it is refused. */
static int add_row(snake_sim_env_t *e, const sim_env_reader_t *rd, long ln, int section,
                   const double *v, char *err, size_t errlen)
{
    snake_wall_t w;
    w.x0 = v[0];
    w.y0 = v[1];
    w.x1 = v[2];
    w.y1 = v[3];
    w.r = v[4];
    if (section == 3 ? sim_env_on_start_body(v[0], v[1], v[2], rd->body, rd->r_link)
                     : sim_env_wall_on_start_body(&w, rd->body, rd->r_link)) {
        snprintf(err, errlen,
                 "%s:%ld: the %s is within 2 cm of the robot's start body (|x| <= %g m, y = 0, "
                 "radius %g m): the run would start inside or against it",
                 rd->path, ln, section == 3 ? "peg" : "wall", rd->body, rd->r_link);
        return 0;
    }
    if (section == 3 ? !sim_env_add_peg(e, v[0], v[1], v[2]) : !sim_env_add_wall(e, v)) {
        snprintf(err, errlen, "%s:%ld: too many obstacles (at most %d pegs, %d walls)", rd->path,
                 ln, SNAKE_SIM_MAX_PEGS, SNAKE_WORLD_MAX_WALLS);
        return 0;
    }
    return 1;
}

/* One row of the file; 0 with the message in err on a bad one. */
static int file_row(snake_sim_env_t *e, const sim_env_reader_t *rd, long ln, char *buf,
                    int *section, char *err, size_t errlen)
{
    double v[5] = {0.0, 0.0, 0.0, 0.0, 0.0};
    if (buf[0] == '\0' || buf[0] == '#') return 1;
    if (strcmp(buf, "x,y,r") == 0) {
        *section = 3;
        return 1;
    }
    if (strcmp(buf, "x0,y0,x1,y1,r") == 0) {
        *section = 5;
        return 1;
    }
    if (*section == 0) {
        snprintf(err, errlen,
                 "%s:%ld: expected the header line 'x,y,r' (or 'x0,y0,x1,y1,r'), got '%.60s'",
                 rd->path, ln, buf);
        return 0;
    }
    if (!parse_row(buf, *section, v)) {
        snprintf(err, errlen,
                 "%s:%ld: expected %s (plain decimal, in m: |x|, |y| <= %g, r >= 0 and <= %g), "
                 "got '%.60s'",
                 rd->path, ln, *section == 3 ? "3 numbers x,y,r" : "5 numbers x0,y0,x1,y1,r",
                 SNAKE_WORLD_MAX_COORD, SNAKE_WORLD_MAX_RADIUS, buf);
        return 0;
    }
    return add_row(e, rd, ln, *section, v, err, errlen);
}

/* The file, opened for reading only if it is a regular file (a FIFO or a
 * device could block or never end; opening does not wait for a writer);
 * NULL with the message in err. */
static FILE *open_regular(const char *path, char *err, size_t errlen)
{
    struct stat st;
    FILE *f;
    const int fd = open(path, O_RDONLY | O_NONBLOCK);
    if (fd < 0) {
        snprintf(err, errlen, "--obstacles: cannot read '%s': %s", path, strerror(errno));
        return NULL;
    }
    if (fstat(fd, &st) != 0 || !S_ISREG(st.st_mode) ||
        fcntl(fd, F_SETFL, fcntl(fd, F_GETFL) & ~O_NONBLOCK) != 0) {
        snprintf(err, errlen, "--obstacles: '%s' is not a regular file", path);
        (void)close(fd);
        return NULL;
    }
    f = fdopen(fd, "r");
    if (f == NULL) {
        snprintf(err, errlen, "--obstacles: cannot read '%s': %s", path, strerror(errno));
        (void)close(fd);
    }
    return f;
}

/* More lines than any obstacle file the program can hold (pegs and walls
 * are capped far below it). */
#define SNAKE_SIM_MAX_OBSTACLE_LINES 100000L

snake_status_t sim_env_load_file(snake_sim_env_t *e, const sim_env_reader_t *rd, char *err,
                                 size_t errlen)
{
    char buf[512];
    long ln = 0;
    int section = 0, read_errno;
    FILE *f = open_regular(rd->path, err, errlen);
    if (f == NULL) return SNAKE_E_IO;
    for (;;) {
        errno = 0;
        if (fgets(buf, sizeof buf, f) == NULL) break;
        ln++;
        /* a line with no end within the buffer (or with NUL bytes), or an
         * endless file, is not an obstacle file */
        if ((strchr(buf, '\n') == NULL && !feof(f)) || ln > SNAKE_SIM_MAX_OBSTACLE_LINES) {
            snprintf(err, errlen, "%s:%ld: %s", rd->path, ln,
                     ln > SNAKE_SIM_MAX_OBSTACLE_LINES ? "too many lines for an obstacle file"
                                                       : "line too long, or not text");
            fclose(f);
            return SNAKE_E_RANGE;
        }
        if (ln == 1 && strncmp(buf, "\xEF\xBB\xBF", 3u) == 0) /* a UTF-8 BOM */
            memmove(buf, buf + 3, strlen(buf + 3) + 1u);
        chomp(buf);
        if (!file_row(e, rd, ln, buf, &section, err, errlen)) {
            fclose(f);
            return SNAKE_E_RANGE;
        }
    }
    read_errno = errno;
    if (ferror(f)) {
        snprintf(err, errlen, "--obstacles: reading '%s' failed: %s", rd->path,
                 strerror(read_errno != 0 ? read_errno : EIO));
        fclose(f);
        return SNAKE_E_IO;
    }
    fclose(f);
    if (section == 0) {
        snprintf(err, errlen, "%s:1: empty obstacle file (expected the header line 'x,y,r')",
                 rd->path);
        return SNAKE_E_RANGE;
    }
    return SNAKE_OK;
}

snake_status_t snake_sim_env_write(const snake_sim_env_t *e, const char *path, char *err,
                                   size_t errlen)
{
    sim_out_t out;
    FILE *f;
    int i;
    if (e == NULL || path == NULL || err == NULL || errlen == 0u) return SNAKE_E_NULL;
    if (sim_out_open(&out, path, err, errlen) != 0) return SNAKE_E_IO;
    f = out.f;
    fprintf(f, "x,y,r\n");
    for (i = 0; i < e->n_pegs; ++i)
        fprintf(f, "%.9g,%.9g,%.9g\n", e->pegs[i].x, e->pegs[i].y, e->pegs[i].r);
    if (e->n_walls > 0) fprintf(f, "x0,y0,x1,y1,r\n");
    for (i = 0; i < e->n_walls; ++i) {
        const snake_wall_t *w = &e->walls[i];
        fprintf(f, "%.9g,%.9g,%.9g,%.9g,%.9g\n", w->x0, w->y0, w->x1, w->y1, w->r);
    }
    (void)sim_out_check(&out);
    return sim_out_close(&out, err, errlen) == 0 ? SNAKE_OK : SNAKE_E_IO;
}
