/* The program's outputs against hostile targets and values: a FIFO that no process reads is an
 * error, not a hang; an empty file name is refused; no control character from the command line
 * reaches the terminal through a message (docs/hardening.md). */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include <signal.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli_common.h"
#include "cli_out.h"
#include "outputs.h"

static char dir[64];

static int setup(void **state)
{
    (void)state;
    snprintf(dir, sizeof dir, "/tmp/vds_test_out_XXXXXX");
    return mkdtemp(dir) ? 0 : -1;
}

static int teardown(void **state)
{
    (void)state;
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    return system(cmd) == 0 ? 0 : -1;
}

/* Runs the program with the shell line's arguments; stderr (and stdout) into `out`; the exit
 * code, or -1 when it did not exit within 10 s (timeout(1)). */
static int run(const char *args, char *out, size_t cap)
{
    char line[2048];
    snprintf(line, sizeof line, "timeout 10 '%s' %s 2>&1", VDS_BINARY, args);
    FILE *p = popen(line, "r");
    assert_non_null(p);
    const size_t n = fread(out, 1, cap - 1, p);
    out[n] = '\0';
    const int st = pclose(p);
    return WIFEXITED(st) && WEXITSTATUS(st) != 124 ? WEXITSTATUS(st) : -1;
}

static void fifo_without_reader_is_an_error(void **state)
{
    (void)state;
    char fifo[128], args[256], out[4096];
    snprintf(fifo, sizeof fifo, "%s/fifo", dir);
    assert_int_equal(mkfifo(fifo, 0600), 0);
    cli_out o;
    assert_int_equal(cli_out_open(&o, "test", fifo), -1); /* returns at once: no reader */
    snprintf(args, sizeof args, "sweep --case III --csv '%s'", fifo);
    assert_int_equal(run(args, out, sizeof out), 4);
    assert_non_null(strstr(out, "no process reads"));
}

static void empty_file_name_is_refused(void **state)
{
    (void)state;
    cli_out o;
    assert_int_equal(cli_out_open(&o, "test", ""), -1);
    char out[4096];
    /* on the command line an empty value is a usage error naming the option */
    assert_int_equal(run("sweep --case III --csv ''", out, sizeof out), 1);
    assert_non_null(strstr(out, "vds sweep: option --csv: an empty value"));
    assert_int_equal(run("eval --vehicle '' --ratios 4.3", out, sizeof out), 1);
    assert_non_null(strstr(out, "vds eval: option --vehicle: an empty value; allowed: a readable"));
    /* the last seed of a report's Monte Carlo within 32 bits, as drive's and simulate's */
    assert_int_equal(run("report --seed 4294967295 --out /nonexistent/r", out, sizeof out), 1);
    assert_non_null(strstr(out, "the last seed would be 4294967314"));
}

/* An escape sequence in a choice, a list item, an output path, an unknown command, a course
 * and an axle group: every message shows it escaped ('?' from the command line, \xNN from the
 * library), never the ESC byte. */
static void no_control_characters_in_messages(void **state)
{
    (void)state;
    static const char *const cases[] = {
        "eval --driveline $'\\033[31m'",
        "optimize --norm $'\\033[31m'",
        "sweep --case $'\\033[31m'",
        "drive --drivelines $'\\033[31m'",
        "simulate --drivelines open,$'\\033[31m'",
        "sweep --case III --csv /nonexistent/$'\\033[31m'",
        "$'\\033[31m'",
        "eval --ratios $'4\\033[2J'",
        "drive --course $'circle:\\033[31m'",
        "sweep --case I --axles $'1:\\033[31m'",
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        char args[512], out[4096];
        snprintf(args, sizeof args, "%s", cases[k]);
        char cmd[1024]; /* through bash for the $'..' quoting */
        snprintf(cmd, sizeof cmd, "timeout 10 bash -c \"'%s' %s\" 2>&1", VDS_BINARY, args);
        FILE *p = popen(cmd, "r");
        assert_non_null(p);
        const size_t n = fread(out, 1, sizeof out - 1, p);
        out[n] = '\0';
        const int st = pclose(p);
        if (!(WIFEXITED(st) && WEXITSTATUS(st) >= 1 && WEXITSTATUS(st) <= 4))
            fail_msg("%s: exit %d", cases[k], WIFEXITED(st) ? WEXITSTATUS(st) : -1);
        if (memchr(out, 0x1b, n))
            fail_msg("%s: an ESC byte in \"%s\"", cases[k], out);
        if (!strchr(out, '?') && !strstr(out, "\\x1B")) /* the CLI's '?', the library's \xNN */
            fail_msg("%s: the value is not shown escaped: \"%s\"", cases[k], out);
    }
}

/* Numbers are plain decimals (no hex, blanks, inf), the drive's power budget is at least 1 W,
 * seed ranges end at 4294967295, and a course no driveline can finish exits 3. */
static void numbers_ranges_and_outcomes(void **state)
{
    (void)state;
    static const struct {
        const char *args;
        int code;
    } cases[] = {
        {"eval --ratios 0x10", 1},
        {"eval --ratios ' 4.3'", 1},
        {"eval --ratios inf", 1},
        {"eval --ratios 4.3", 0},
        {"eval --F-sum 5e-324 --ratios 4.3", 1},
        {"drive --mode power:0x10 --distance 1", 1},
        {"drive --mode 'power: 1' --distance 1", 1},
        {"drive --mode power:0.5 --distance 1", 1},
        {"drive --mode power:50000 --distance 1 --drivelines locked --no-steady --quiet", 0},
        {"drive --mode power:1 --distance 1 --drivelines locked --no-steady --quiet", 3},
        {"drive --latency-ms 0x1f --distance 1", 1},
        {"drive --latency-ms 10,,20 --distance 1", 1},
        {"drive --seed 4294967293 --runs 6 --distance 1", 1},
        {"simulate --seed 4294967295 --runs 2 --distance 1", 1},
        {"simulate --seed 4294967295 --distance 1 --quiet", 0},
    };
    char out[8192];
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        const int code = run(cases[k].args, out, sizeof out);
        if (code != cases[k].code)
            fail_msg("vds %s: exit %d, expected %d: %s", cases[k].args, code, cases[k].code, out);
        if (cases[k].code == 1 && !strstr(out, "allowed"))
            fail_msg("vds %s: the message does not say what is allowed: %s", cases[k].args, out);
    }
    /* a terrain nobody can cross: every driveline ends stuck, exit 3 with the reason */
    char ice[128], args[256];
    snprintf(ice, sizeof ice, "%s/ice.json", dir);
    FILE *f = fopen(ice, "w");
    assert_non_null(f);
    fputs("{\"name\":\"ice\",\"mu_px\":{\"process\":\"constant\",\"value\":0.001},"
          "\"radius_factor\":{\"process\":\"constant\",\"value\":1}}", f);
    fclose(f);
    snprintf(args, sizeof args, "drive --terrain '%s' --distance 50 --drivelines open,locked "
             "--no-steady --quiet", ice);
    assert_int_equal(run(args, out, sizeof out), 3);
    assert_non_null(strstr(out, "every driveline ended stuck"));
}

/* The option entries of `vds CMD --help` whose values are numbers ("value <=" in the allowed
 * text): for each, its name and lower bound. Returns how many. */
static size_t numeric_options(const char *help, char names[][32], double *lo, size_t cap)
{
    size_t n = 0;
    const char *p = strstr(help, "\nOptions:\n");
    assert_non_null(p);
    const char *end = strstr(p, "\nExit codes:");
    assert_non_null(end);
    for (p = strstr(p, "\n  --"); p && p < end && n < cap;) {
        const char *next = strstr(p + 1, "\n  --");
        const char *stop = next && next < end ? next : end;
        char entry[2048];
        const size_t len = (size_t)(stop - p) < sizeof entry ? (size_t)(stop - p) : sizeof entry - 1;
        memcpy(entry, p, len);
        entry[len] = '\0';
        size_t w = 0; /* the entry on one line, blanks collapsed (the help wraps it) */
        for (size_t r = 0; entry[r]; ++r)
            if (!(entry[r] == ' ' || entry[r] == '\n') || (w > 0 && entry[w - 1] != ' '))
                entry[w++] = entry[r] == '\n' ? ' ' : entry[r];
        entry[w] = '\0';
        const char *a = strstr(entry, "allowed: ");
        const char *v = a ? strstr(a, " value <=") : NULL;
        if (v) {
            const char *name = entry + 2; /* after "--" (the entry's leading blanks collapsed) */
            const size_t nlen = strcspn(name, " ");
            snprintf(names[n], sizeof names[n], "%.*s", (int)(nlen < 31 ? nlen : 31), name);
            const char *b = v - 1; /* the bound before "<= value" or "< value" */
            while (b > a && *b != ' ')
                --b;
            while (b > a && b[-1] != ' ')
                --b;
            lo[n++] = strtod(b, NULL);
        }
        p = next && next < end ? next : NULL;
    }
    return n;
}

/* No option takes a subnormal number (|v| < 2.2e-308, docs/hardening.md): each numeric option
 * of every command refuses 5e-324, -5e-324 and 1e-310, saying it underflows where the range
 * reaches zero and that it is out of range elsewhere; 0 itself stays allowed where the range
 * has it (--F-sum 0, --latency-ms 0). */
static void no_option_takes_a_subnormal(void **state)
{
    (void)state;
    static const char *const commands[] = {"eval", "optimize", "sweep", "simulate", "report",
                                           "drive"};
    static char help[1 << 16], out[8192];
    char names[48][32], args[256];
    double lo[48];
    size_t tested = 0, underflow = 0;
    for (size_t c = 0; c < sizeof commands / sizeof commands[0]; ++c) {
        snprintf(args, sizeof args, "%.20s --help", commands[c]);
        assert_int_equal(run(args, help, sizeof help), 0);
        const size_t n = numeric_options(help, names, lo, 48);
        if (n == 0 && strcmp(commands[c], "sweep") != 0) /* sweep has whole numbers only */
            fail_msg("vds %s --help: no numeric option found", commands[c]);
        for (size_t k = 0; k < n; ++k) {
            static const char *const tiny[] = {"5e-324", "-5e-324", "1e-310"};
            for (size_t t = 0; t < 3; ++t) {
                /* the required options (lists are read once the vehicle is known) */
                const char *base = strcmp(commands[c], "sweep") == 0 ? "--case I"
                                   : strcmp(commands[c], "eval") == 0 && strcmp(names[k], "ratios") != 0
                                       ? "--ratios 4.3" : "";
                snprintf(args, sizeof args, "%.20s %s --%.31s %.10s", commands[c], base, names[k],
                         tiny[t]);
                const int code = run(args, out, sizeof out);
                const int reaches_zero = tiny[t][0] == '-' ? lo[k] < 0.0 : lo[k] <= 0.0;
                const char *want = reaches_zero ? "underflows" : "is out of range";
                if (code != 1 || !strstr(out, want) || !strstr(out, tiny[t]))
                    fail_msg("vds %s: exit %d, want 1 and '%s': %s", args, code, want, out);
                underflow += reaches_zero ? 1u : 0u;
                ++tested;
            }
        }
    }
    if (tested < 3 * 24 || underflow < 16) /* 26 numeric options in the tables now */
        fail_msg("%zu probes, %zu of them about zero: fewer options than the tables have", tested,
                 underflow);
    static const struct {
        const char *args;
        int code;
    } more[] = {
        {"drive --latency-ms 5e-324", 1},
        {"drive --latency-ms 0,1e-320", 1},
        {"eval --F-sum 0 --ratios 4.3", 0},
        {"eval --F-sum -0 --ratios 4.3", 0},
        {"eval --F-sum 2.2250738585072014e-308 --ratios 4.3", 0}, /* the smallest normal */
        {"drive --latency-ms 0 --distance 0.5 --drivelines vds --no-steady --quiet", 0},
    };
    for (size_t k = 0; k < sizeof more / sizeof more[0]; ++k) {
        const int code = run(more[k].args, out, sizeof out);
        if (code != more[k].code || (code == 1 && !strstr(out, "underflows")))
            fail_msg("vds %s: exit %d, expected %d: %s", more[k].args, code, more[k].code, out);
    }
}

/* -0 and what rounds to it print as 0 in every writer: CSV cells, JSON numbers (cJSON alone
 * prints "-0"), text (docs/hardening.md, "Never NaN"). */
static void negative_zero_prints_as_zero(void **state)
{
    (void)state;
    cJSON *o = cJSON_CreateObject();
    cli_json_number(o, "a", -0.0);
    cJSON *arr = cJSON_AddArrayToObject(o, "b");
    cJSON_AddItemToArray(arr, cli_json_value(-0.0));
    cJSON_AddItemToArray(arr, cli_json_value(-1e-300));
    cJSON_AddItemToArray(arr, cli_json_value(NAN));
    char *text = cJSON_PrintUnformatted(o);
    assert_string_equal(text, "{\"a\":0,\"b\":[0,-1e-300,null]}");
    free(text);
    cJSON_Delete(o);
    assert_string_equal(cli_fixed(-0.0, 3).s, "0.000");
    assert_string_equal(cli_fixed(-1e-9, 3).s, "0.000");
    assert_string_equal(cli_general(-0.0, 6).s, "0");
    char path[128], cells[64];
    snprintf(path, sizeof path, "%s/zero.csv", dir);
    cli_out f;
    assert_int_equal(cli_out_open(&f, "test", path), 0);
    out_csv_number(&f, -0.0, 9);
    cli_out_putc(&f, ',');
    out_csv_number(&f, -2.5e-7, 9);
    cli_out_putc(&f, ',');
    out_csv_number(&f, NAN, 9);
    assert_int_equal(cli_out_close(&f), 0);
    FILE *in = fopen(path, "r");
    assert_non_null(in);
    assert_non_null(fgets(cells, sizeof cells, in));
    fclose(in);
    assert_string_equal(cells, "0,-2.5e-07,");
}

int main(void)
{
    signal(SIGPIPE, SIG_IGN);
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(fifo_without_reader_is_an_error),
        cmocka_unit_test(empty_file_name_is_refused),
        cmocka_unit_test(no_control_characters_in_messages),
        cmocka_unit_test(numbers_ranges_and_outcomes),
        cmocka_unit_test(no_option_takes_a_subnormal),
        cmocka_unit_test(negative_zero_prints_as_zero),
    };
    return cmocka_run_group_tests(tests, setup, teardown);
}
