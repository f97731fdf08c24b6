#define _POSIX_C_SOURCE 200809L
#include "cli_opt.h"
#include "escape.h"
#include "../io/decimal.h"

#include <errno.h>
#include <float.h>
#include <getopt.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define MAX_OPTS 48
#define HELP_WIDTH 92

#define AT(dest, opt, type) ((type *)(void *)((char *)(dest) + (opt)->offset))

static int is_flag(const cli_opt *o) { return o->kind == CLI_SET || o->kind == CLI_CLEAR; }

const cli_opt *cli_find(const cli_command *c, const char *name)
{
    for (size_t k = 0; k < c->n_opts; ++k)
        if (strcmp(c->opts[k].name, name) == 0)
            return &c->opts[k];
    return NULL;
}

/* A range bound as people write it: 1000, 0.02, 1e6, 1e-6, 4294967295 (large and small values
 * in the shortest exponent form that gives the same double). */
static void bound_text(double v, char *buf, size_t cap)
{
    char t[40];
    snprintf(t, sizeof t, "%.10g", v);
    if (v != 0.0 && (fabs(v) >= 1e5 || fabs(v) < 1e-4))
        for (int p = 1; p <= 17; ++p) {
            snprintf(t, sizeof t, "%.*g", p, v);
            if (strtod(t, NULL) == v)
                break;
        }
    char *e = strchr(t, 'e');
    if (e) { /* 1e+06 -> 1e6, 1e-06 -> 1e-6 */
        char *p = e + 1, *q = e + 1;
        if (*p == '+')
            ++p;
        if (*p == '-')
            *q++ = *p++;
        while (*p == '0' && p[1])
            ++p;
        memmove(q, p, strlen(p) + 1);
    }
    snprintf(buf, cap, "%s", t);
}

static void choices_text(const cli_choice *ch, char *buf, size_t cap)
{
    size_t len = 0;
    buf[0] = '\0';
    for (; ch && ch->name; ++ch)
        if (!ch->hidden) {
            const int n = snprintf(buf + len, cap - len, "%s%s", len ? ", " : "", ch->name);
            if (n < 0 || (size_t)n >= cap - len)
                return;
            len += (size_t)n;
        }
}

void cli_allowed_text(const cli_opt *o, char *buf, size_t cap)
{
    char lo[40], hi[40], list[256];
    bound_text(o->lo, lo, sizeof lo);
    bound_text(o->hi, hi, sizeof hi);
    switch (o->kind) {
    case CLI_REAL:
        snprintf(buf, cap, "%s %s value <= %s", lo, o->lo_open ? "<" : "<=", hi);
        return;
    case CLI_LIST:
        snprintf(buf, cap, "one number per wheel, separated by commas, or one number for every "
                 "wheel; each %s %s value <= %s", lo, o->lo_open ? "<" : "<=", hi);
        return;
    case CLI_WHOLE:
        snprintf(buf, cap, "a whole number from %s to %s", lo, hi);
        return;
    case CLI_CHOICE:
        choices_text(o->choices, list, sizeof list);
        snprintf(buf, cap, "%s", list);
        return;
    case CLI_CHOICES:
        choices_text(o->choices, list, sizeof list);
        snprintf(buf, cap, "one or more of %s, separated by commas, each once", list);
        return;
    case CLI_TEXT:
        snprintf(buf, cap, "%s", o->names ? o->names() : o->allowed ? o->allowed : "a value");
        return;
    case CLI_SET:
    case CLI_CLEAR:
        break;
    }
    snprintf(buf, cap, "no value");
}

/* ---- values -------------------------------------------------------------------------------- */

int cli_parse_real(const char *cmd, const char *label, const char *text, const cli_opt *o,
                   double *out)
{
    char allowed[128];
    cli_allowed_text(o, allowed, sizeof allowed);
    char *end = NULL;
    errno = 0;
    const double v = strtod(text, &end);
    const int range_err = errno == ERANGE;
    if (!decimal_syntax(text) || end == text || *end != '\0' || isnan(v) ||
        (isinf(v) && !range_err)) {
        fprintf(stderr, "vds %s: option %s: value '%s' is not a finite number; allowed: %s (a "
                        "decimal number)\n", cmd, label, cli_text(text).s, allowed);
        return 0;
    }
    if (range_err && isinf(v)) { /* overflow: |v| = HUGE_VAL, outside every range of the tables */
        fprintf(stderr, "vds %s: option %s: value %s is out of range; allowed: %s\n", cmd, label,
                cli_text(text).s, allowed);
        return 0;
    }
    /* Underflow: strtod's ERANGE with a finite result (0 or a subnormal), or a subnormal result
     * (|v| below the smallest normal double, 2.2e-308) however strtod got it. Never accepted: a
     * subnormal is no quantity of the model and loses precision in every operation. When the
     * range holds values of that sign below 2.2e-308 in magnitude (a range about or from zero)
     * the message says it underflows, otherwise that it is out of range. */
    const int in = (o->lo_open ? v > o->lo : v >= o->lo) && v <= o->hi;
    if (range_err || fpclassify(v) == FP_SUBNORMAL) {
        const int negative = text[0] == '-';
        const int tiny_in = negative ? o->lo < 0.0 && o->hi > -DBL_MIN : o->lo < DBL_MIN && o->hi > 0.0;
        const int zero_in = (o->lo_open ? 0.0 > o->lo : 0.0 >= o->lo) && 0.0 <= o->hi;
        if (tiny_in)
            fprintf(stderr, "vds %s: option %s: value %s underflows (its magnitude is below the "
                    "smallest normal double, 2.2e-308); give %sa value of larger magnitude; allowed: %s\n",
                    cmd, label, cli_text(text).s, zero_in ? "0 or " : "", allowed);
        else
            fprintf(stderr, "vds %s: option %s: value %s is out of range; allowed: %s\n", cmd,
                    label, cli_text(text).s, allowed);
        return 0;
    }
    if (!in) {
        fprintf(stderr, "vds %s: option %s: value %s is out of range; allowed: %s\n", cmd, label,
                cli_text(text).s, allowed);
        return 0;
    }
    *out = v == 0.0 ? 0.0 : v; /* -0 is 0 */
    return 1;
}

static int parse_whole(const char *cmd, const cli_opt *o, const char *text, long *out)
{
    char *end = NULL;
    errno = 0;
    const long v = strtol(text, &end, 10);
    if (end == text || *end != '\0' || errno == ERANGE || (double)v < o->lo || (double)v > o->hi) {
        char allowed[128];
        cli_allowed_text(o, allowed, sizeof allowed);
        fprintf(stderr, "vds %s: option --%s: value '%s' is not allowed; allowed: %s\n", cmd,
                o->name, cli_text(text).s, allowed);
        return 0;
    }
    *out = v;
    return 1;
}

static int find_choice(const cli_choice *ch, const char *text, size_t len, int *value)
{
    for (; ch && ch->name; ++ch)
        if (strlen(ch->name) == len && strncmp(ch->name, text, len) == 0) {
            *value = ch->value;
            return 1;
        }
    return 0;
}

static int parse_choices(const char *cmd, const cli_opt *o, const char *text, unsigned *mask)
{
    char allowed[256];
    cli_allowed_text(o, allowed, sizeof allowed);
    *mask = 0;
    if (!*text) {
        fprintf(stderr, "vds %s: option --%s: empty; allowed: %s\n", cmd, o->name, allowed);
        return 0;
    }
    for (const char *p = text;;) {
        const char *comma = strchr(p, ',');
        const size_t len = comma ? (size_t)(comma - p) : strlen(p);
        int value;
        if (!find_choice(o->choices, p, len, &value)) {
            char item[128];
            snprintf(item, sizeof item, "%.*s", (int)(len < 127 ? len : 127), p);
            fprintf(stderr, "vds %s: option --%s: '%s' is not allowed; allowed: %s\n", cmd,
                    o->name, cli_text(item).s, allowed);
            return 0;
        }
        if (*mask & (1u << value)) { /* a list names each choice once */
            char item[128];
            snprintf(item, sizeof item, "%.*s", (int)(len < 127 ? len : 127), p);
            fprintf(stderr, "vds %s: option --%s: '%s' is given more than once; give each once; "
                    "allowed: %s\n", cmd, o->name, cli_text(item).s, allowed);
            return 0;
        }
        *mask |= 1u << value;
        if (!comma)
            return 1;
        p = comma + 1;
    }
}

int cli_parse_list(const char *cmd, const cli_opt *o, const char *text, size_t n, double *out)
{
    size_t count = 0;
    char item[64], allowed[128];
    cli_allowed_text(o, allowed, sizeof allowed);
    for (const char *p = text;;) {
        const char *comma = strchr(p, ',');
        const size_t len = comma ? (size_t)(comma - p) : strlen(p);
        if (len == 0 || len >= sizeof item) {
            fprintf(stderr, "vds %s: option --%s: '%s' is not a list of %zu numbers; allowed: %s\n",
                    cmd, o->name, cli_text(text).s, n, allowed);
            return 0;
        }
        memcpy(item, p, len);
        item[len] = '\0';
        if (count < n) {
            char label[96];
            snprintf(label, sizeof label, "--%s (item %zu)", o->name, count + 1);
            if (!cli_parse_real(cmd, label, item, o, &out[count]))
                return 0;
        }
        ++count;
        if (!comma)
            break;
        p = comma + 1;
    }
    if (count == 1 && n > 1) { /* one value for every wheel */
        for (size_t i = 1; i < n; ++i)
            out[i] = out[0];
        return 1;
    }
    if (count != n) {
        fprintf(stderr, "vds %s: option --%s: %zu values given; the vehicle has %zu wheels: one "
                        "value each, or one value for every wheel\n", cmd, o->name, count, n);
        return 0;
    }
    return 1;
}

static void apply_defaults(const cli_command *c, void *dest)
{
    for (size_t k = 0; k < c->n_opts; ++k) {
        const cli_opt *o = &c->opts[k];
        switch (o->kind) {
        case CLI_SET:
        case CLI_CLEAR:
        case CLI_CHOICE: *AT(dest, o, int) = o->ival; break;
        case CLI_CHOICES: *AT(dest, o, unsigned) = (unsigned)o->ival; break;
        case CLI_TEXT:
        case CLI_LIST: *AT(dest, o, const char *) = o->sval; break;
        case CLI_REAL: *AT(dest, o, double) = o->dval; break;
        case CLI_WHOLE: *AT(dest, o, long) = (long)o->dval; break;
        }
    }
}

/* Stores the value of option o; 1, or 0 after a message. */
static int store(const char *cmd, const cli_opt *o, const char *val, void *dest)
{
    char label[64];
    snprintf(label, sizeof label, "--%s", o->name);
    switch (o->kind) {
    case CLI_SET: *AT(dest, o, int) = 1; return 1;
    case CLI_CLEAR: *AT(dest, o, int) = 0; return 1;
    case CLI_TEXT:
    case CLI_LIST:
        if (val[0] == '\0') { /* an empty file name, folder or list is never meant */
            char allowed[256];
            cli_allowed_text(o, allowed, sizeof allowed);
            fprintf(stderr, "vds %s: option %s: an empty value; allowed: %s\n", cmd, label, allowed);
            return 0;
        }
        *AT(dest, o, const char *) = val;
        return 1;
    case CLI_REAL: return cli_parse_real(cmd, label, val, o, AT(dest, o, double));
    case CLI_WHOLE: return parse_whole(cmd, o, val, AT(dest, o, long));
    case CLI_CHOICES: return parse_choices(cmd, o, val, AT(dest, o, unsigned));
    case CLI_CHOICE:
        if (find_choice(o->choices, val, strlen(val), AT(dest, o, int)))
            return 1;
        {
            char allowed[256];
            cli_allowed_text(o, allowed, sizeof allowed);
            fprintf(stderr, "vds %s: option --%s: value '%s' is not allowed; allowed: %s\n", cmd,
                    o->name, cli_text(val).s, allowed);
        }
        return 0;
    }
    return 0;
}

/* ---- the parser ---------------------------------------------------------------------------- */

static void list_options(const cli_command *c, char *buf, size_t cap)
{
    size_t len = 0;
    buf[0] = '\0';
    for (size_t k = 0; k <= c->n_opts; ++k) {
        const int n = snprintf(buf + len, cap - len, "%s--%s", k ? ", " : "",
                               k < c->n_opts ? c->opts[k].name : "help");
        if (n < 0 || (size_t)n >= cap - len)
            return;
        len += (size_t)n;
    }
}

/* The message for an argument getopt_long did not accept (unknown, abbreviated, or a flag given
 * a value). */
static void reject(const cli_command *c, const char *arg)
{
    const char *cmd = c->name;
    char name[64];
    const char *eq = strchr(arg, '=');
    const size_t len = eq ? (size_t)(eq - arg) : strlen(arg);
    snprintf(name, sizeof name, "%.*s", (int)(len < sizeof name ? len : sizeof name - 1), arg);
    const cli_opt *o = strncmp(name, "--", 2) == 0 ? cli_find(c, name + 2) : NULL;
    if (o && eq && is_flag(o)) {
        fprintf(stderr, "vds %s: option --%s takes no value (got '%s')\n", cmd, o->name,
                cli_text(eq + 1).s);
        return;
    }
    if (strcmp(name, "--help") == 0 && eq) {
        fprintf(stderr, "vds %s: option --help takes no value (got '%s')\n", cmd, cli_text(eq + 1).s);
        return;
    }
    char all[1024];
    list_options(c, all, sizeof all);
    if (arg[0] == '-' && arg[1] != '-')
        fprintf(stderr, "vds %s: unknown option '%s'; options are long (--name); allowed: %s\n",
                cmd, cli_text(name).s, all);
    else
        fprintf(stderr, "vds %s: unknown option '%s'; allowed: %s (see vds %s --help)\n", cmd,
                cli_text(name).s, all, cmd);
}

/* After the options: the required ones given, at most one of each exclusive group. */
static int check_given(const cli_command *c, const int *given)
{
    for (size_t k = 0; k < c->n_opts; ++k) {
        const cli_opt *o = &c->opts[k];
        if ((o->flags & CLI_REQUIRED) && !given[k]) {
            char allowed[256];
            cli_allowed_text(o, allowed, sizeof allowed);
            fprintf(stderr, "vds %s: option --%s is required: %s; allowed: %s (see vds %s --help)\n",
                    c->name, o->name, o->help, allowed, c->name);
            return 0;
        }
        for (size_t j = k + 1; o->group && given[k] && j < c->n_opts; ++j)
            if (given[j] && c->opts[j].group && strcmp(o->group, c->opts[j].group) == 0) {
                fprintf(stderr, "vds %s: give --%s or --%s, not both\n", c->name, o->name,
                        c->opts[j].name);
                return 0;
            }
    }
    return 1;
}

int cli_parse(const cli_command *c, cli_out *so, int argc, char **argv, void *dest)
{
    struct option longopts[MAX_OPTS + 2];
    const size_t n = c->n_opts < MAX_OPTS ? c->n_opts : MAX_OPTS;
    int given[MAX_OPTS] = {0};
    for (size_t k = 0; k < n; ++k) {
        longopts[k].name = c->opts[k].name;
        longopts[k].has_arg = is_flag(&c->opts[k]) ? no_argument : required_argument;
        longopts[k].flag = NULL;
        longopts[k].val = 256 + (int)k;
    }
    const struct option help = {"help", no_argument, NULL, 256 + MAX_OPTS};
    const struct option end = {NULL, 0, NULL, 0};
    longopts[n] = help;
    longopts[n + 1] = end;
    apply_defaults(c, dest);
    opterr = 0;
    optind = 0; /* glibc: start afresh (the program may parse more than once, the fuzzer does) */
    for (;;) {
        const int at = optind ? optind : 1; /* no permutation ("+"): the option is argv[at] */
        int index = -1;
        const int r = getopt_long(argc, argv, "+:", longopts, &index);
        if (r == -1)
            break;
        const char *arg = argv[at];
        if (r == ':') {
            const cli_opt *o = strncmp(arg, "--", 2) == 0 ? cli_find(c, arg + 2) : NULL;
            char allowed[256];
            if (o)
                cli_allowed_text(o, allowed, sizeof allowed);
            fprintf(stderr, "vds %s: option %s needs a value%s%s (see vds %s --help)\n", c->name,
                    arg, o ? "; allowed: " : "", o ? allowed : "", c->name);
            return CLI_BAD;
        }
        if (r == '?' || index < 0) {
            reject(c, arg);
            return CLI_BAD;
        }
        const char *eq = strchr(arg, '=');
        const size_t len = eq ? (size_t)(eq - arg) : strlen(arg);
        if (len - 2 != strlen(longopts[index].name)) {
            fprintf(stderr, "vds %s: option '%.*s' is abbreviated; write it in full: --%s\n",
                    c->name, (int)len, arg, longopts[index].name);
            return CLI_BAD;
        }
        if (r == 256 + MAX_OPTS) {
            cli_help(c, so);
            return CLI_HELP;
        }
        const cli_opt *o = &c->opts[r - 256];
        if (!is_flag(o) && !eq && strncmp(optarg, "--", 2) == 0 && optarg[2] != '\0') {
            char allowed[256];
            cli_allowed_text(o, allowed, sizeof allowed);
            fprintf(stderr, "vds %s: option --%s needs a value (got the option '%s'); allowed: %s\n",
                    c->name, o->name, cli_text(optarg).s, allowed);
            return CLI_BAD;
        }
        if (given[r - 256]++ && !is_flag(o) && !(o->flags & CLI_REPEATABLE)) {
            fprintf(stderr, "vds %s: option --%s is given more than once; give it once\n", c->name,
                    o->name);
            return CLI_BAD;
        }
        if (!store(c->name, o, optarg, dest))
            return CLI_BAD;
    }
    if (optind < argc) {
        fprintf(stderr, "vds %s: unexpected argument '%s'; options start with -- and take their "
                        "value as --name VALUE or --name=VALUE (see vds %s --help)\n",
                c->name, cli_text(argv[optind]).s, c->name);
        return CLI_BAD;
    }
    return check_given(c, given) ? CLI_PARSED : CLI_BAD;
}

/* ---- the help text ------------------------------------------------------------------------- */

/* Writes text word by word from column `col`, wrapping at HELP_WIDTH to column `indent`;
 * returns the column after it. */
static size_t wrap(cli_out *out, const char *text, size_t col, size_t indent)
{
    for (const char *p = text; *p;) {
        if (*p == '\n') { /* an explicit line break */
            cli_out_printf(out, "\n%*s", (int)indent, "");
            col = indent;
            ++p;
            continue;
        }
        if (*p == ' ') {
            ++p;
            continue;
        }
        const size_t len = strcspn(p, " \n");
        if (col > indent && col + 1 + len > HELP_WIDTH) {
            cli_out_printf(out, "\n%*s", (int)indent, "");
            col = indent;
        } else if (col > indent) {
            cli_out_putc(out, ' ');
            ++col;
        }
        cli_out_write(out, p, len);
        col += len;
        p += len;
    }
    return col;
}

static void usage_item(const cli_opt *o, char *buf, size_t cap)
{
    if (is_flag(o))
        snprintf(buf, cap, "--%s", o->name);
    else
        snprintf(buf, cap, "--%s %s", o->name, o->metavar ? o->metavar : "VALUE");
}

static void usage(const cli_command *c, cli_out *out)
{
    char prefix[64];
    snprintf(prefix, sizeof prefix, "usage: vds %s", c->name);
    cli_out_puts(out, prefix);
    const size_t indent = strlen(prefix) + 1;
    size_t col = indent - 1;
    int done[MAX_OPTS] = {0};
    for (size_t k = 0; k < c->n_opts && k < MAX_OPTS; ++k) {
        if (done[k])
            continue;
        char item[512] = "", one[128];
        const cli_opt *o = &c->opts[k];
        const int required = (o->flags & CLI_REQUIRED) != 0;
        size_t len = (size_t)snprintf(item, sizeof item, "%s", required ? "" : "[");
        for (size_t j = k; j < c->n_opts && j < MAX_OPTS; ++j) {
            const cli_opt *q = &c->opts[j];
            if (j != k && !(o->group && q->group && strcmp(o->group, q->group) == 0))
                continue;
            done[j] = 1;
            usage_item(q, one, sizeof one);
            len += (size_t)snprintf(item + len, sizeof item - len, "%s%s", j != k ? " | " : "", one);
            if (len >= sizeof item)
                len = sizeof item - 1;
        }
        snprintf(item + len, sizeof item - len, "%s", required ? "" : "]");
        /* an item is never split across lines */
        if (col > indent && col + 1 + strlen(item) > HELP_WIDTH) {
            cli_out_printf(out, "\n%*s", (int)indent, "");
            col = indent;
        } else {
            cli_out_putc(out, ' ');
            ++col;
        }
        cli_out_puts(out, item);
        col += strlen(item);
    }
    cli_out_puts(out, "\n");
}

static void option_entry(const cli_opt *o, size_t width, cli_out *out)
{
    char head[128], text[1024], allowed[256], def[128] = "";
    if (is_flag(o))
        snprintf(head, sizeof head, "  --%s", o->name);
    else
        snprintf(head, sizeof head, "  --%s %s", o->name, o->metavar ? o->metavar : "VALUE");
    if (o->deflt)
        snprintf(def, sizeof def, "%s", o->deflt);
    else if ((o->kind == CLI_REAL || o->kind == CLI_WHOLE) && !isnan(o->dval))
        bound_text(o->dval, def, sizeof def);
    else if ((o->kind == CLI_TEXT || o->kind == CLI_LIST) && o->sval)
        snprintf(def, sizeof def, "%s", o->sval);
    else if (o->kind == CLI_CHOICE)
        for (const cli_choice *ch = o->choices; ch && ch->name; ++ch)
            if (ch->value == o->ival && !ch->hidden) {
                snprintf(def, sizeof def, "%s", ch->name);
                break;
            }
    size_t len = (size_t)snprintf(text, sizeof text, "%s", o->help);
    if (!is_flag(o) && !(o->kind == CLI_TEXT && !o->allowed && !o->names) && len < sizeof text) {
        cli_allowed_text(o, allowed, sizeof allowed);
        len += (size_t)snprintf(text + len, sizeof text - len, "; allowed: %s", allowed);
    }
    if (def[0] && len < sizeof text)
        len += (size_t)snprintf(text + len, sizeof text - len, "; default %s", def);
    if ((o->flags & CLI_REQUIRED) && len < sizeof text)
        snprintf(text + len, sizeof text - len, " (required)");
    cli_out_puts(out, head);
    size_t col = strlen(head);
    if (col + 2 > width) {
        cli_out_printf(out, "\n%*s", (int)width, "");
    } else {
        cli_out_printf(out, "%*s", (int)(width - col), "");
    }
    col = width;
    wrap(out, text, col, width);
    cli_out_putc(out, '\n');
}

void cli_help(const cli_command *c, cli_out *out)
{
    usage(c, out);
    cli_out_puts(out, "\n");
    cli_out_puts(out, c->summary); /* laid out by hand: it has lists */
    cli_out_puts(out, "\nOptions:\n");
    size_t width = 0;
    for (size_t k = 0; k < c->n_opts; ++k) {
        const cli_opt *o = &c->opts[k];
        const size_t w = 4 + strlen(o->name) + (is_flag(o) ? 0 : 1 + strlen(o->metavar ? o->metavar : "VALUE"));
        if (w > width)
            width = w;
    }
    width = width + 2 > 26 ? 26 : width + 2;
    for (size_t k = 0; k < c->n_opts; ++k)
        option_entry(&c->opts[k], width, out);
    const cli_opt help = {.name = "help", .kind = CLI_SET, .help = "print this text and exit"};
    option_entry(&help, width, out);
    cli_out_puts(out, "\nExit codes:\n");
    for (size_t k = 0; k < c->n_exits; ++k) {
        cli_out_printf(out, "  %d  ", c->exits[k].code);
        wrap(out, c->exits[k].meaning, 5, 5);
        cli_out_putc(out, '\n');
    }
}
