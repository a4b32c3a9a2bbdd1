/* SPDX-License-Identifier: MIT
 * opt_help.c - the help text of a table-driven command line (opt_table.h):
 * plain, Markdown, or the bare option names.
 */
#include <string.h>

#include "opt_table.h"

#define HELP_COL   26 /* where the help text starts */
#define HELP_WIDTH 79

/* The value of row r in opts as --help shows it, in buf[len]. */
static void show_value(const opt_row_t *r, const void *opts, char *buf, size_t len)
{
    const char *field = (const char *)opts + r->offset;
    const char *s;
    double d;
    int i;
    size_t k;
    buf[0] = '\0';
    switch (r->kind) {
    case OPT_NUM:
        memcpy(&d, field, sizeof d);
        snprintf(buf, len, "%g", d / (r->scale != 0.0 ? r->scale : 1.0));
        break;
    case OPT_INT:
        memcpy(&i, field, sizeof i);
        if (r->hex)
            snprintf(buf, len, "0x%X", (unsigned)i);
        else
            snprintf(buf, len, "%d", i);
        break;
    case OPT_WORD:
        memcpy(&i, field, sizeof i);
        snprintf(buf, len, "?");
        for (k = 0; r->words[k].word != NULL; ++k) {
            if (r->words[k].value == i) {
                snprintf(buf, len, "%s", r->words[k].word);
                break;
            }
        }
        break;
    case OPT_FLAG:
        memcpy(&i, field, sizeof i);
        snprintf(buf, len, "%s", i ? "on" : "off");
        break;
    case OPT_FILE:
    case OPT_IFACE:
        memcpy(&s, field, sizeof s);
        snprintf(buf, len, "%s", s != NULL ? s : "none");
        break;
    case OPT_CUSTOM:
        if (r->show != NULL) r->show(opts, buf, len);
        break;
    }
}

/* "default X" plus "; Y for a, b" for the cases that differ, in buf[len]. */
static void show_default(const opt_row_t *r, const void *const *defaults, const char *const *names,
                         size_t n, char *buf, size_t len)
{
    char base[128], v[128], w[128];
    size_t k, j, used;
    if (r->deflt != NULL) {
        snprintf(buf, len, "default %s", r->deflt);
        return;
    }
    show_value(r, defaults[0], base, sizeof base);
    used = (size_t)snprintf(buf, len, "default %s", base);
    for (k = 1; k < n && used < len; ++k) {
        int first = 1;
        show_value(r, defaults[k], v, sizeof v);
        for (j = 1; j < k && first; ++j) { /* this value listed already */
            show_value(r, defaults[j], w, sizeof w);
            if (strcmp(v, w) == 0) first = 0;
        }
        if (!first || strcmp(v, base) == 0) continue;
        used += (size_t)snprintf(buf + used, len - used, "; %s for %s", v, names[k]);
        for (j = k + 1; j < n && used < len; ++j) {
            show_value(r, defaults[j], w, sizeof w);
            if (strcmp(v, w) == 0)
                used += (size_t)snprintf(buf + used, len - used, ", %s", names[j]);
        }
    }
}

/* The range, default and where of r: "2..64; default 10; only with X". */
static void details(const opt_table_t *t, const opt_row_t *r, const void *const *defaults,
                    const char *const *names, size_t n, char *buf, size_t len)
{
    char d[256];
    size_t used = 0;
    unsigned b;
    buf[0] = '\0';
    if (r->kind == OPT_NUM) used = (size_t)snprintf(buf, len, "%g to %g; ", r->lo, r->hi);
    if (r->kind == OPT_INT && r->hex)
        used = (size_t)snprintf(buf, len, "0x%lX to 0x%lX; ", (unsigned long)r->lo,
                                (unsigned long)r->hi);
    else if (r->kind == OPT_INT)
        used = (size_t)snprintf(buf, len, "%ld to %ld; ", (long)r->lo, (long)r->hi);
    show_default(r, defaults, names, n, d, sizeof d);
    used += (size_t)snprintf(buf + used, len - used, "%s", d);
    for (b = 0; b < 32u && b < t->n_where && used < len; ++b) {
        if (r->where & (1u << b)) {
            const int first = (r->where & ((1u << b) - 1u)) == 0u;
            used += (size_t)snprintf(buf + used, len - used, "%s%s",
                                     first ? "; only with " : " or ", t->where_names[b]);
        }
    }
}

/* The name and value of r: "--links N", "--friction coulomb|viscous". */
static void synopsis(const opt_row_t *r, char *buf, size_t len)
{
    size_t used = (size_t)snprintf(buf, len, "%s", r->name), k;
    if (r->kind == OPT_FLAG) return;
    if (r->kind != OPT_WORD || r->arg != NULL) {
        snprintf(buf + used, len - used, " %s", r->arg != NULL ? r->arg : "X");
        return;
    }
    for (k = 0; r->words[k].word != NULL && used < len; ++k)
        used +=
            (size_t)snprintf(buf + used, len - used, "%s%s", k == 0 ? " " : "|", r->words[k].word);
}

/* text, word-wrapped at HELP_WIDTH, starting at column col, continuation
 * lines indented to HELP_COL. */
static void wrap(FILE *f, const char *text, int col)
{
    const char *p = text;
    while (*p != '\0') {
        size_t w = strcspn(p, " ");
        if (col > HELP_COL && col + 1 + (int)w > HELP_WIDTH) {
            fprintf(f, "\n%*s", HELP_COL, "");
            col = HELP_COL;
        } else if (col > HELP_COL) {
            fputc(' ', f);
            col++;
        }
        fprintf(f, "%.*s", (int)w, p);
        col += (int)w;
        p += w;
        while (*p == ' ') ++p;
    }
    fputc('\n', f);
}

static void row_plain(FILE *f, const opt_table_t *t, const opt_row_t *r, const void *const *defs,
                      const char *const *names, size_t n)
{
    char syn[256], det[512], text[1536];
    int col;
    synopsis(r, syn, sizeof syn);
    details(t, r, defs, names, n, det, sizeof det);
    snprintf(text, sizeof text, "%s (%s)", r->help, det);
    col = fprintf(f, "  %s", syn);
    if (col >= HELP_COL - 1) {
        fprintf(f, "\n%*s", HELP_COL, "");
    } else {
        fprintf(f, "%*s", HELP_COL - col, "");
    }
    wrap(f, text, HELP_COL);
}

static void row_markdown(FILE *f, const opt_table_t *t, const opt_row_t *r, const void *const *defs,
                         const char *const *names, size_t n)
{
    char syn[256], det[512];
    synopsis(r, syn, sizeof syn);
    details(t, r, defs, names, n, det, sizeof det);
    fprintf(f, "- `%s`: %s (%s)\n", syn, r->help, det);
}

static int group_used(const opt_table_t *t, int g)
{
    size_t b, k;
    for (b = 0; b < t->n_blocks; ++b) {
        for (k = 0; k < t->blocks[b].n; ++k) {
            if (t->blocks[b].rows[k].group == g) return 1;
        }
    }
    return 0;
}

static void builtin_help(FILE *f, int markdown)
{
    static const char *const rows[][2] = {
        {"--help, -h", "this text, on stdout"},
        {"--help-markdown", "the option list as Markdown, on stdout"},
        {"--list-options", "every option name the parser takes, one a line"}};
    size_t k;
    fprintf(f, markdown ? "\n**built in**\n\n" : "built in:\n");
    for (k = 0; k < sizeof rows / sizeof rows[0]; ++k) {
        if (markdown)
            fprintf(f, "- `%s`: %s\n", rows[k][0], rows[k][1]);
        else
            fprintf(f, "  %-*s%s\n", HELP_COL - 2, rows[k][0], rows[k][1]);
    }
}

int opt_help(FILE *f, const opt_table_t *t, const void *const *defaults, const char *const *names,
             size_t n_defaults, int markdown)
{
    size_t g, b, k;
    int first = 1;
    if (f == NULL || t == NULL || defaults == NULL || n_defaults == 0u) return -1;
    if (!markdown && t->usage != NULL) fputs(t->usage, f);
    for (g = 0; g < t->n_groups; ++g) {
        if (!group_used(t, (int)g)) continue;
        fprintf(f, markdown ? "%s**%s**\n\n" : "%s%s:\n", markdown && !first ? "\n" : "",
                t->groups[g]);
        first = 0;
        for (b = 0; b < t->n_blocks; ++b) {
            for (k = 0; k < t->blocks[b].n; ++k) {
                const opt_row_t *r = &t->blocks[b].rows[k];
                if (r->group != (int)g) continue;
                if (markdown)
                    row_markdown(f, t, r, defaults, names, n_defaults);
                else
                    row_plain(f, t, r, defaults, names, n_defaults);
            }
        }
    }
    builtin_help(f, markdown);
    if (!markdown && t->epilog != NULL) fputs(t->epilog, f);
    return (fflush(f) != 0 || ferror(f)) ? -1 : 0;
}

int opt_list(FILE *f, const opt_table_t *t)
{
    size_t b, k;
    if (f == NULL || t == NULL) return -1;
    for (b = 0; b < t->n_blocks; ++b) {
        for (k = 0; k < t->blocks[b].n; ++k) fprintf(f, "%s\n", t->blocks[b].rows[k].name);
    }
    fputs("--help\n-h\n--help-markdown\n--list-options\n", f);
    return (fflush(f) != 0 || ferror(f)) ? -1 : 0;
}
