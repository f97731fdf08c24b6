/* The command line of every vds command: one declarative table of options per command, one
 * parser (getopt_long: long options only, "--name value" or "--name=value") and the --help text
 * generated from the same table (usage line, one entry per option with its meaning, range and
 * default, and every exit code the command can return).
 *
 * The parser stores each value into the command's option struct at the entry's offset; it
 * applies the table's defaults first, so a default is written in one place. Errors print
 * "vds CMD: ..." naming the option, the value and what is allowed: unknown or abbreviated
 * options, missing values, values of flags, repeated options, two options of one exclusive
 * group, missing required options and stray arguments. */
#ifndef VDS_CLI_OPT_H
#define VDS_CLI_OPT_H

#include <stddef.h>

#include "cli_out.h"

typedef enum {
    CLI_SET,     /* flag, int: set to 1 */
    CLI_CLEAR,   /* flag, int: set to 0 (--allow-skid clears no_skid) */
    CLI_TEXT,    /* const char *: the value as given */
    CLI_REAL,    /* double in [lo, hi] (or (lo, hi] with lo_open) */
    CLI_WHOLE,   /* long in [lo, hi] */
    CLI_CHOICE,  /* int: the value of one of `choices` */
    CLI_CHOICES, /* unsigned: bit (1 << value) of each of a comma-separated list of `choices` */
    CLI_LIST     /* const char *: a comma-separated list of numbers in [lo, hi], one per wheel,
                    parsed once the vehicle is known (cli_parse_list) */
} cli_kind;

typedef struct {
    const char *name; /* NULL ends a list */
    int value;
    int hidden;       /* accepted but not listed (aliases) */
} cli_choice;

enum { CLI_REQUIRED = 1u, CLI_REPEATABLE = 2u };

typedef struct {
    const char *name;    /* without "--" */
    cli_kind kind;
    size_t offset;       /* of the value in the command's option struct */
    const char *metavar; /* "FILE", "M" (not for flags) */
    const char *help;    /* what it means */
    /* the default, stored before parsing: dval (REAL, WHOLE), sval (TEXT), ival (CHOICE,
     * CHOICES); REAL with NAN means "not given" (the command computes it) */
    double dval;
    const char *sval;
    int ival;
    const char *deflt;   /* the default as shown in --help; generated when NULL */
    double lo, hi;       /* REAL, WHOLE, LIST */
    int lo_open;         /* REAL, LIST: lo < v instead of lo <= v */
    const cli_choice *choices;
    const char *allowed; /* what is allowed, when not generated (TEXT) */
    const char *(*names)(void); /* TEXT: the allowed names, known at run time (presets) */
    const char *group;   /* options of one group exclude each other */
    unsigned flags;      /* CLI_REQUIRED, CLI_REPEATABLE (flags always are) */
} cli_opt;

typedef struct {
    int code;
    const char *meaning;
} cli_exit_doc;

typedef struct {
    const char *name;    /* "eval" */
    const char *summary; /* the text between the usage line and the options, as written
                            (lines of at most 92 characters, ending in a newline) */
    const cli_opt *opts;
    size_t n_opts;
    const cli_exit_doc *exits; /* every exit code the command can return */
    size_t n_exits;
} cli_command;

#define CLI_COUNT(a) (sizeof(a) / sizeof((a)[0]))

/* Results of cli_parse. */
enum { CLI_PARSED = 0, CLI_BAD = 1, CLI_HELP = 2 };

/* Parses argv[1..argc-1] (argv[0] is the command's name) into dest. Returns CLI_PARSED,
 * CLI_BAD after a message, or CLI_HELP after writing the help text to `so` (standard output;
 * the caller closes it). */
int cli_parse(const cli_command *c, cli_out *so, int argc, char **argv, void *dest);

/* Writes the help text of c. */
void cli_help(const cli_command *c, cli_out *o);

/* The table entry called `name` (without "--"); NULL if none. */
const cli_opt *cli_find(const cli_command *c, const char *name);

/* What option `opt` allows, as in messages and --help ("1e-6 <= value <= 1e6"). */
void cli_allowed_text(const cli_opt *opt, char *buf, size_t cap);

/* A number for option `label` within opt's range; 1, or 0 after a message. */
int cli_parse_real(const char *cmd, const char *label, const char *text, const cli_opt *opt,
                   double *out);

/* The n numbers of a CLI_LIST option's text, each within its range; 1, or 0 after a message. */
int cli_parse_list(const char *cmd, const cli_opt *opt, const char *text, size_t n, double *out);


#endif
