/* SPDX-License-Identifier: MIT
 * opt_table.h - a command line described by a table: one row per option
 * (name, kind of value, range, default, group, where it applies, help), a
 * parser that is a loop over the rows, and the --help text (plain or
 * Markdown) generated from the same rows.
 *
 * A program lists its rows in blocks (opt_block_t), one or a few per
 * option group, so two programs can share a block; the table joins them
 * (blocks[]: --list-options order; --help prints group by group, within a
 * group in block then row order). opt_check_table checks the join. Each row sets one field of the
 * program's options struct (offsetof). Values are parsed with sim_num.h: numbers plain decimal, in
 * [lo, hi] (stored times scale, e.g. SIM_DEG for an option taken in
 * degrees); integers decimal (with hex set also 0x hex). A value is never
 * an option: a value starting with "--", or "-h", is refused ("--csv needs
 * a value, got the option '--help'"); write ./--help for such a file. A
 * FILE or IFACE value may not be empty.
 *
 * Built in (every program): --help and -h (the usage text on stdout),
 * --help-markdown (the option list as Markdown, for the docs),
 * --list-options (every option name the parser takes, one a line). Any of
 * them, as an argument of its own anywhere (not as another option's value),
 * stops the parse.
 *
 * Where an option applies: the program defines up to 32 context bits (a
 * scenario, a mode, "the bus is on", "--seed was given", ...) with a phrase
 * each ("--scenario peg-field"); a row's `where` is the set of bits of
 * which any one makes it apply (0: always). After parsing, the program
 * computes the bits of the run and opt_check_where refuses the first given
 * option that does not apply: "--seed: only with --scenario peg-field".
 *
 * Messages are one line in err[errlen] (control characters replaced by
 * '?'); all but the value errors of sim_num.h end with " (see PROG --help)".
 */
#ifndef OPT_TABLE_H
#define OPT_TABLE_H

#include <stddef.h>
#include <stdio.h>

#define OPT_MAX_GIVEN 128 /* distinct options one command line may give */

typedef enum {
    OPT_NUM,   /* double: a number in [lo, hi], stored times scale */
    OPT_INT,   /* int: an integer in [lo, hi] (hex: also 0x...) */
    OPT_WORD,  /* int: one of words[] (its value) */
    OPT_FLAG,  /* int: set to 1; takes no value */
    OPT_FILE,  /* const char *: a file name (not empty); points into argv */
    OPT_IFACE, /* const char *: an interface name (not empty); points into argv */
    OPT_CUSTOM /* custom() parses the value */
} opt_kind_t;

typedef struct {
    const char *word;
    int value;
} opt_word_t;

/* A custom value: parse v for option name into opts. 0; OPT_ERROR with a
 * complete message in err (a value error of sim_num.h); OPT_ERROR_SEE with
 * a message to which " (see PROG --help)" is added. */
typedef int (*opt_parse_fn)(void *opts, const char *name, const char *v, char *err, size_t errlen);
/* A custom value as --help shows it (the default): into buf[len]. */
typedef void (*opt_show_fn)(const void *opts, char *buf, size_t len);

typedef struct {
    const char *name;        /* "--links" */
    opt_kind_t kind;         /* see above */
    const char *arg;         /* the value in --help ("N", "DEG", "FILE"); WORD: NULL = "a|b|c" */
    double lo, hi;           /* NUM, INT: the range, in command-line units */
    double scale;            /* NUM: stored = value * scale (0: 1) */
    int hex;                 /* INT: 0x hex too */
    const opt_word_t *words; /* WORD: the choices, ended by {NULL, 0} */
    size_t offset;           /* of the field it sets (double, int or const char *) */
    opt_parse_fn parse;      /* CUSTOM */
    opt_show_fn show;        /* CUSTOM: the default (NULL: deflt) */
    const char *deflt;       /* the default as --help shows it; NULL: read from the defaults */
    int group;               /* index into the table's group titles */
    unsigned where;          /* context bits; any one makes it apply; 0: always */
    int early;               /* parsed before the others (it sets the defaults: --scenario) */
    const char *help;        /* the help text, one sentence or a few */
} opt_row_t;

typedef struct {
    const opt_row_t *rows;
    size_t n;
} opt_block_t;

typedef struct {
    const char *prog;          /* "snakesim" */
    const char *usage;         /* the first lines of --help, each ending in '\n' */
    const char *epilog;        /* the last lines (NULL: none) */
    const opt_block_t *blocks; /* the options, in --help order within each group */
    size_t n_blocks;
    const char *const *groups; /* group titles ("robot and ground") */
    size_t n_groups;
    const char *const *where_names; /* context bit i: its phrase ("--scenario peg-field") */
    size_t n_where;
    const opt_block_t *foreign; /* another program's options, refused with foreign_why */
    size_t n_foreign;
    const char *foreign_why; /* "snakesim's, not the controller's" */
} opt_table_t;

/* What a command line gave: the rows, in order of first appearance. */
typedef struct {
    const opt_row_t *row[OPT_MAX_GIVEN];
    size_t n;
} opt_given_t;

enum {
    OPT_PARSED = 0,
    OPT_HELP = 1,
    OPT_HELP_MARKDOWN = 2,
    OPT_LIST = 3,
    OPT_ERROR = -1,
    OPT_ERROR_SEE = -2 /* opt_parse_fn only */
};

/* The first pass: a built-in (--help, ...) anywhere as an argument of its
 * own, then the early rows, in order. OPT_HELP / _HELP_MARKDOWN / _LIST
 * (nothing else parsed), OPT_PARSED, or OPT_ERROR with the message. */
int opt_parse_early(const opt_table_t *t, void *opts, int argc, char **argv, char *err,
                    size_t errlen);

/* The second pass: every other row, in order (a later value overrides an
 * earlier one); g lists what was given (early rows included). OPT_PARSED or
 * OPT_ERROR with the message. */
int opt_parse_rest(const opt_table_t *t, void *opts, int argc, char **argv, opt_given_t *g,
                   char *err, size_t errlen);

/* OPT_ERROR with "OPT: only with X or Y (see PROG --help)" for the first
 * given option none of whose bits is in ctx; else OPT_PARSED. */
int opt_check_where(const opt_table_t *t, const opt_given_t *g, unsigned ctx, char *err,
                    size_t errlen);

/* The join of t's blocks: OPT_PARSED with their rows' number in *n_rows
 * (the sum of the blocks' n; n_rows may be NULL), or OPT_ERROR with one
 * line in err[errlen] if a block is empty, a name stands twice (in the
 * blocks, or in both the blocks and the foreign ones) or a row's group is
 * not one of t's groups. */
int opt_check_table(const opt_table_t *t, size_t *n_rows, char *err, size_t errlen);

/* 1 if the option called name was given. */
int opt_was_given(const opt_given_t *g, const char *name);

/* The row called name (NULL: none). */
const opt_row_t *opt_find(const opt_table_t *t, const char *name);

/* A usage error: the formatted message plus " (see PROG --help)", one
 * line, in err[errlen]. Returns OPT_ERROR. */
int opt_error(const opt_table_t *t, char *err, size_t errlen, const char *fmt, ...)
#if defined(__GNUC__)
    __attribute__((format(printf, 4, 5)))
#endif
    ;

/* The usage text (markdown 0) or the option list as Markdown (1) on f. The
 * defaults shown are read from defaults[0]; where defaults[k] (k > 0, a
 * case called names[k], e.g. a scenario) shows another value, it is added:
 * "default 10; 20 with concertina". 0; -1 if writing f failed. */
int opt_help(FILE *f, const opt_table_t *t, const void *const *defaults, const char *const *names,
             size_t n_defaults, int markdown);

/* Every option name, built-ins included, one a line. 0; -1 on a write error. */
int opt_list(FILE *f, const opt_table_t *t);

#endif /* OPT_TABLE_H */
