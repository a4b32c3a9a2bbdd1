/* SPDX-License-Identifier: MIT
 * opt_table.c - the table-driven command line (opt_table.h): parsing.
 * The help text is in opt_help.c.
 */
#include "opt_table.h"

#include <stdarg.h>
#include <string.h>

#include "sim_num.h"

static const char *const builtins[] = {"--help", "-h", "--help-markdown", "--list-options"};
static const int builtin_code[] = {OPT_HELP, OPT_HELP, OPT_HELP_MARKDOWN, OPT_LIST};

/* Control characters in a message (from an echoed argument) become '?'. */
static void one_line(char *s)
{
    for (; *s != '\0'; ++s) {
        if ((unsigned char)*s < 0x20u || *s == 0x7f) *s = '?';
    }
}

int opt_error(const opt_table_t *t, char *err, size_t errlen, const char *fmt, ...)
{
    va_list ap;
    size_t len;
    if (err == NULL || errlen == 0u) return OPT_ERROR;
    va_start(ap, fmt);
    vsnprintf(err, errlen, fmt, ap);
    va_end(ap);
    len = strlen(err);
    snprintf(err + len, errlen - len, " (see %s --help)", t != NULL ? t->prog : "?");
    one_line(err);
    return OPT_ERROR;
}

static const opt_row_t *find_in(const opt_block_t *b, size_t nb, const char *name)
{
    size_t i, k;
    for (i = 0; i < nb; ++i) {
        for (k = 0; k < b[i].n; ++k) {
            if (strcmp(b[i].rows[k].name, name) == 0) return &b[i].rows[k];
        }
    }
    return NULL;
}

const opt_row_t *opt_find(const opt_table_t *t, const char *name)
{
    if (t == NULL || name == NULL) return NULL;
    return find_in(t->blocks, t->n_blocks, name);
}

/* The rows of blocks[0..nb) called name: their number. */
static size_t count_in(const opt_block_t *b, size_t nb, const char *name)
{
    size_t i, k, c = 0;
    for (i = 0; i < nb; ++i) {
        for (k = 0; k < b[i].n; ++k) c += strcmp(b[i].rows[k].name, name) == 0;
    }
    return c;
}

int opt_check_table(const opt_table_t *t, size_t *n_rows, char *err, size_t errlen)
{
    size_t i, k, n = 0;
    if (t == NULL || t->blocks == NULL) return opt_error(t, err, errlen, "no table");
    for (i = 0; i < t->n_blocks; ++i) {
        const opt_block_t *b = &t->blocks[i];
        if (b->rows == NULL || b->n == 0u) return opt_error(t, err, errlen, "block %zu empty", i);
        for (k = 0; k < b->n; ++k) {
            const opt_row_t *r = &b->rows[k];
            if (r->group < 0 || (size_t)r->group >= t->n_groups)
                return opt_error(t, err, errlen, "%s: group %d of %zu", r->name, r->group,
                                 t->n_groups);
            if (count_in(t->blocks, t->n_blocks, r->name) != 1u ||
                (t->foreign != NULL && count_in(t->foreign, t->n_foreign, r->name) != 0u))
                return opt_error(t, err, errlen, "%s: more than one row", r->name);
        }
        n += b->n;
    }
    if (n_rows != NULL) *n_rows = n;
    return OPT_PARSED;
}

/* 1 if s reads as an option, so it is not taken as a value. */
static int looks_like_option(const char *s)
{
    return strncmp(s, "--", 2) == 0 || strcmp(s, "-h") == 0;
}

static int builtin(const char *a)
{
    size_t i;
    for (i = 0; i < sizeof builtins / sizeof builtins[0]; ++i) {
        if (strcmp(a, builtins[i]) == 0) return builtin_code[i];
    }
    return OPT_PARSED;
}

/* "a, b or c" for a WORD row, in buf[len]. */
static void word_list(const opt_row_t *r, char *buf, size_t len)
{
    size_t k, n = 0, used = 0;
    while (r->words[n].word != NULL) ++n;
    buf[0] = '\0';
    for (k = 0; k < n && used < len; ++k) {
        const char *sep = k == 0 ? "" : (k + 1 == n ? " or " : ", ");
        used += (size_t)snprintf(buf + used, len - used, "%s%s", sep, r->words[k].word);
    }
}

static int set_word(const opt_table_t *t, const opt_row_t *r, void *opts, const char *v, char *err,
                    size_t errlen)
{
    char expect[256];
    size_t k;
    for (k = 0; r->words[k].word != NULL; ++k) {
        if (strcmp(v, r->words[k].word) == 0) {
            memcpy((char *)opts + r->offset, &r->words[k].value, sizeof(int));
            return OPT_PARSED;
        }
    }
    word_list(r, expect, sizeof expect);
    return opt_error(t, err, errlen, "%s: expected %s, got '%s'", r->name, expect, v);
}

/* The value v of row r into opts. */
static int set_value(const opt_table_t *t, const opt_row_t *r, void *opts, const char *v, char *err,
                     size_t errlen)
{
    char *field = (char *)opts + r->offset;
    double d = 0.0;
    long l = 0;
    switch (r->kind) {
    case OPT_NUM:
        if (sim_parse_num(r->name, v, r->lo, r->hi, &d, err, errlen) != 0) break;
        d *= r->scale != 0.0 ? r->scale : 1.0;
        memcpy(field, &d, sizeof d);
        return OPT_PARSED;
    case OPT_INT:
        if (sim_parse_int(r->name, v, (long)r->lo, (long)r->hi, r->hex, &l, err, errlen) != 0)
            break;
        {
            const int i = (int)l;
            memcpy(field, &i, sizeof i);
        }
        return OPT_PARSED;
    case OPT_WORD: return set_word(t, r, opts, v, err, errlen);
    case OPT_FILE:
    case OPT_IFACE:
        if (v[0] == '\0') {
            return opt_error(t, err, errlen, "%s: empty %s", r->name,
                             r->kind == OPT_FILE ? "file name" : "interface name");
        }
        memcpy(field, &v, sizeof v);
        return OPT_PARSED;
    case OPT_CUSTOM:
        l = r->parse != NULL ? r->parse(opts, r->name, v, err, errlen) : OPT_ERROR;
        if (l == OPT_PARSED) return OPT_PARSED;
        if (l == OPT_ERROR_SEE) {
            const size_t len = strlen(err);
            snprintf(err + len, errlen - len, " (see %s --help)", t->prog);
        }
        break;
    case OPT_FLAG: return OPT_PARSED;
    }
    one_line(err);
    return OPT_ERROR;
}

/* The row of argv[*i] and its value (NULL for a flag), *i moved past it.
 * OPT_PARSED; a built-in's code; OPT_ERROR with the message. */
static int next(const opt_table_t *t, int argc, char **argv, int *i, const opt_row_t **row,
                const char **value, char *err, size_t errlen)
{
    const char *a = argv[*i];
    const opt_row_t *r = opt_find(t, a);
    *row = r;
    *value = NULL;
    if (r == NULL) {
        if (builtin(a) != OPT_PARSED) return builtin(a);
        if (find_in(t->foreign, t->n_foreign, a) != NULL) {
            return opt_error(t, err, errlen, "%s is not a %s option: it is %s", a, t->prog,
                             t->foreign_why);
        }
        return opt_error(t, err, errlen, "unknown option '%s'", a);
    }
    if (r->kind == OPT_FLAG) return OPT_PARSED;
    if (*i + 1 >= argc) return opt_error(t, err, errlen, "%s needs a value", a);
    if (looks_like_option(argv[*i + 1])) {
        return opt_error(t, err, errlen, "%s needs a value, got the option '%s'", a, argv[*i + 1]);
    }
    *i += 1;
    *value = argv[*i];
    return OPT_PARSED;
}

int opt_parse_early(const opt_table_t *t, void *opts, int argc, char **argv, char *err,
                    size_t errlen)
{
    int i;
    if (t == NULL || opts == NULL || argv == NULL || err == NULL || errlen == 0u) return OPT_ERROR;
    err[0] = '\0';
    for (i = 1; i < argc; ++i) { /* a built-in anywhere, not as a value */
        const opt_row_t *r = opt_find(t, argv[i]);
        if (builtin(argv[i]) != OPT_PARSED) return builtin(argv[i]);
        if (r != NULL && r->kind != OPT_FLAG && !r->early) ++i;
        if (r != NULL && r->early) { /* its value is checked now, in order */
            const char *v;
            int st = next(t, argc, argv, &i, &r, &v, err, errlen);
            if (st == OPT_PARSED) st = set_value(t, r, opts, v, err, errlen);
            if (st != OPT_PARSED) return st;
        }
    }
    return OPT_PARSED;
}

static void note(opt_given_t *g, const opt_row_t *r)
{
    size_t k;
    for (k = 0; k < g->n; ++k) {
        if (g->row[k] == r) return;
    }
    if (g->n < OPT_MAX_GIVEN) g->row[g->n++] = r;
}

int opt_parse_rest(const opt_table_t *t, void *opts, int argc, char **argv, opt_given_t *g,
                   char *err, size_t errlen)
{
    int i;
    if (t == NULL || opts == NULL || argv == NULL || g == NULL || err == NULL || errlen == 0u)
        return OPT_ERROR;
    err[0] = '\0';
    g->n = 0;
    for (i = 1; i < argc; ++i) {
        const opt_row_t *r;
        const char *v;
        int st = next(t, argc, argv, &i, &r, &v, err, errlen);
        if (st != OPT_PARSED) return st == OPT_ERROR ? st : OPT_PARSED; /* a built-in: seen early */
        note(g, r);
        if (r->early) continue;
        if (r->kind == OPT_FLAG) {
            const int one = 1;
            memcpy((char *)opts + r->offset, &one, sizeof one);
        } else if (set_value(t, r, opts, v, err, errlen) != OPT_PARSED) {
            return OPT_ERROR;
        }
    }
    return OPT_PARSED;
}

int opt_was_given(const opt_given_t *g, const char *name)
{
    size_t k;
    if (g == NULL || name == NULL) return 0;
    for (k = 0; k < g->n; ++k) {
        if (strcmp(g->row[k]->name, name) == 0) return 1;
    }
    return 0;
}

int opt_check_where(const opt_table_t *t, const opt_given_t *g, unsigned ctx, char *err,
                    size_t errlen)
{
    char need[512];
    size_t k, used;
    unsigned b;
    if (t == NULL || g == NULL || err == NULL || errlen == 0u) return OPT_ERROR;
    for (k = 0; k < g->n; ++k) {
        const opt_row_t *r = g->row[k];
        if (r->where == 0u || (r->where & ctx) != 0u) continue;
        need[0] = '\0';
        for (b = 0, used = 0; b < 32u && b < t->n_where && used < sizeof need; ++b) {
            if (r->where & (1u << b)) {
                used += (size_t)snprintf(need + used, sizeof need - used, "%s%s",
                                         used == 0 ? "" : " or ", t->where_names[b]);
            }
        }
        return opt_error(t, err, errlen, "%s: only with %s", r->name, need);
    }
    return OPT_PARSED;
}
