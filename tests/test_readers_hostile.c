/* Hostile input to the vehicle and terrain readers: special files (FIFO, devices, directories,
 * sockets, over-size files), JSON that RFC 8259 forbids but cJSON accepts, names that would
 * inject code or terminal sequences, NULL arguments. Every rejection must come at once, with
 * the documented status and a message that starts with the source, names the place and what is
 * allowed, and holds no control character. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <time.h>
#include <unistd.h>

#include "vds/terrain_file.h"
#include "vds/vehicle_file.h"

/* ---- helpers --------------------------------------------------------------------------------- */

static char tmpdir[64];

static int make_dir(void **state)
{
    (void)state;
    snprintf(tmpdir, sizeof tmpdir, "/tmp/vds-hostile-XXXXXX");
    return mkdtemp(tmpdir) ? 0 : -1;
}

static int remove_dir(void **state)
{
    (void)state;
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmpdir);
    return system(cmd) == 0 ? 0 : -1;
}

static const char *tmp(const char *name)
{
    static char path[4][160];
    static int k;
    k = (k + 1) % 4;
    snprintf(path[k], sizeof path[k], "%s/%s", tmpdir, name);
    return path[k];
}

static void write_file(const char *path, const char *bytes, size_t len)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(bytes, 1, len, f), len);
    assert_int_equal(fclose(f), 0);
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

/* A message starts with "SOURCE: ", holds every needle, and no byte a terminal would act on. */
static void assert_message(const char *err, const char *source, const char *n1, const char *n2)
{
    const size_t ls = strlen(source);
    if (strncmp(err, source, ls) != 0 || strncmp(err + ls, ": ", 2) != 0)
        fail_msg("message \"%s\" does not start with \"%s: \"", err, source);
    if ((n1 && !strstr(err, n1)) || (n2 && !strstr(err, n2)))
        fail_msg("message \"%s\" lacks \"%s\" / \"%s\"", err, n1 ? n1 : "", n2 ? n2 : "");
    for (const unsigned char *p = (const unsigned char *)err; *p; ++p)
        if (*p < 0x20 || *p >= 0x7F)
            fail_msg("message \"%s\" holds the byte 0x%02X", err, *p);
    assert_true(strlen(err) < VDS_ERRMSG_LEN);
}

static const char *const base =
    "{\"name\":\"t\",\"mass_kg\":2000,\"u_fd\":4,\"omega_0_rad_s\":30,"
    "\"resistance\":{\"F_sum_N\":1500},"
    "\"wheels\":[{\"name\":\"FL\",\"axle\":1,\"side\":\"center\",\"R_z_N\":9000,\"r0_m\":0.4,"
    "\"K_x_N\":1e5,\"mu_px\":0.6,\"k\":5},"
    "{\"name\":\"RL\",\"axle\":2,\"side\":\"center\",\"R_z_N\":9000,\"r0_m\":0.4,"
    "\"K_x_N\":1e5,\"mu_px\":0.6,\"k\":5,\"motor\":{\"T_max_N_m\":800}}]}";

/* base with the first `from` replaced by to[0, to_len) (from NULL: to appended); its length. */
static size_t edit(char *out, size_t cap, const char *from, const char *to, size_t to_len)
{
    const size_t lb = strlen(base);
    const char *at = from ? strstr(base, from) : base + lb;
    assert_non_null(at);
    const size_t head = (size_t)(at - base), skip = from ? strlen(from) : 0;
    assert_true(head + to_len + (lb - head - skip) < cap);
    memcpy(out, base, head);
    memcpy(out + head, to, to_len);
    memcpy(out + head + to_len, at + skip, lb - head - skip);
    return head + to_len + (lb - head - skip);
}

static vds_status parse_vehicle(const char *text, size_t len, char *err)
{
    vds_vehicle_spec spec;
    return vds_vehicle_parse_buffer(text, len, "cars/t.json", &spec, err);
}

/* ---- 1. special files ------------------------------------------------------------------------ */

/* Both readers on path: status want at once (< 2 s), the message naming the path and needle. */
static void expect_file(const char *path, vds_status want, const char *n1, const char *n2)
{
    char err[VDS_ERRMSG_LEN];
    vds_vehicle_spec v, p4;
    vds_terrain_spec t;
    double t0 = now_s();
    assert_int_equal(vds_vehicle_read_file(path, &v, err), want);
    assert_true(now_s() - t0 < 2.0);
    assert_message(err, path, n1, n2);
    assert_int_equal(vds_vehicle_preset("paper-4x4", &p4), VDS_OK);
    t0 = now_s();
    assert_int_equal(vds_terrain_read_file(path, &p4, &t, err), want);
    assert_true(now_s() - t0 < 2.0);
    assert_message(err, path, n1, n2);
}

static void fifo_returns_at_once(void **state)
{
    (void)state;
    alarm(20); /* a hang kills the test instead of stalling CI */
    const char *fifo = tmp("pipe.json");
    assert_int_equal(mkfifo(fifo, 0600), 0);
    expect_file(fifo, VDS_ERR_IO, "is a FIFO (named pipe); allowed: a regular file", NULL);
    /* a symbolic link to the FIFO is the FIFO */
    const char *link = tmp("link.json");
    assert_int_equal(symlink(fifo, link), 0);
    expect_file(link, VDS_ERR_IO, "is a FIFO", NULL);
    alarm(0);
}

static void devices_directories_sockets_are_refused(void **state)
{
    (void)state;
    alarm(20);
    expect_file("/dev/null", VDS_ERR_IO, "is a character device; allowed: a regular file", NULL);
    expect_file("/dev/zero", VDS_ERR_IO, "is a character device", NULL);
    expect_file(tmpdir, VDS_ERR_IO, "is a directory; allowed: a regular file", NULL);
    const char *sock = tmp("sock");
    const int fd = socket(AF_UNIX, SOCK_STREAM, 0);
    assert_true(fd >= 0);
    struct sockaddr_un a;
    memset(&a, 0, sizeof a);
    a.sun_family = AF_UNIX;
    snprintf(a.sun_path, sizeof a.sun_path, "%s", sock);
    assert_int_equal(bind(fd, (struct sockaddr *)&a, sizeof a), 0);
    expect_file(sock, VDS_ERR_IO, "is a socket; allowed: a regular file", NULL);
    close(fd);
    alarm(0);
}

static void missing_and_unreadable_files_give_the_reason(void **state)
{
    (void)state;
    char want[128];
    snprintf(want, sizeof want, "cannot open the file: %s", strerror(ENOENT));
    expect_file(tmp("none.json"), VDS_ERR_IO, want, NULL);
    snprintf(want, sizeof want, "cannot open the file: %s", strerror(ENOTDIR));
    const char *plain = tmp("plain.json");
    write_file(plain, base, strlen(base));
    char below[200];
    snprintf(below, sizeof below, "%s/x.json", plain);
    expect_file(below, VDS_ERR_IO, want, NULL);
    if (geteuid() != 0) { /* root reads anything */
        assert_int_equal(chmod(plain, 0), 0);
        snprintf(want, sizeof want, "cannot open the file: %s", strerror(EACCES));
        expect_file(plain, VDS_ERR_IO, want, NULL);
        assert_int_equal(chmod(plain, 0600), 0);
    }
}

static void size_is_checked_before_reading(void **state)
{
    (void)state;
    const size_t limit = VDS_INPUT_FILE_MAX_BYTES;
    assert_int_equal(limit, 1048576); /* docs/vehicle-file.md and docs/hardening.md say 1 MiB */
    /* one byte over: a sparse file, so rejecting it without reading is also fast */
    const char *big = tmp("big.json");
    int fd = open(big, O_WRONLY | O_CREAT | O_TRUNC, 0600);
    assert_true(fd >= 0);
    assert_int_equal(ftruncate(fd, (off_t)limit + 1), 0);
    close(fd);
    expect_file(big, VDS_ERR_INPUT, "the file has 1048577 bytes; allowed: at most 1048576 bytes",
                NULL);
    /* a huge sparse file: rejected at once, nothing allocated */
    fd = open(big, O_WRONLY | O_TRUNC);
    assert_true(fd >= 0);
    assert_int_equal(ftruncate(fd, (off_t)1 << 40), 0);
    close(fd);
    expect_file(big, VDS_ERR_INPUT, "the file has 1099511627776 bytes", NULL);
    /* exactly at the limit: a valid vehicle padded with spaces is read */
    char *text = malloc(limit);
    assert_non_null(text);
    memset(text, ' ', limit);
    memcpy(text, base, strlen(base));
    const char *edge = tmp("edge.json");
    write_file(edge, text, limit);
    free(text);
    vds_vehicle_spec v;
    char err[VDS_ERRMSG_LEN];
    assert_int_equal(vds_vehicle_read_file(edge, &v, err), VDS_OK);
    assert_int_equal(v.model.n, 2);
}

static void nul_byte_in_a_file_is_refused(void **state)
{
    (void)state;
    char text[1024];
    const size_t n = edit(text, sizeof text, NULL, "\0 trailing", 10);
    const char *path = tmp("nul.json");
    write_file(path, text, n);
    char err[VDS_ERRMSG_LEN];
    vds_vehicle_spec v;
    assert_int_equal(vds_vehicle_read_file(path, &v, err), VDS_ERR_INPUT);
    char where[64];
    snprintf(where, sizeof where, "not valid JSON at line 1, column %zu", strlen(base) + 1);
    assert_message(err, path, where, "found a NUL byte");
    /* the valid part alone is read: the NUL, not the content, was the error */
    write_file(path, text, strlen(base));
    assert_int_equal(vds_vehicle_read_file(path, &v, err), VDS_OK);
}

/* ---- 2. strict JSON -------------------------------------------------------------------------- */

typedef struct {
    const char *from, *to; /* edit of base (from NULL: append) */
    size_t to_len;         /* 0: strlen(to) */
    const char *n1, *n2;   /* expected in the message */
} json_case;

static const json_case json_cases[] = {
    /* repeated keys, at any depth, also when spelled with escapes */
    {"\"mass_kg\":2000,", "\"mass_kg\":8663,\"mass_kg\":-5,", 0,
     "field 'mass_kg' repeats at line 1, column 28 (first at line 1, column 13)",
     "allowed: each key once per object"},
    {"\"motor\":{\"T_max_N_m\":800}", "\"motor\":{\"T_max_N_m\":800,\"T_max_N_m\":-1}", 0,
     "field 'wheels[1].motor.T_max_N_m' repeats", NULL},
    {"\"mass_kg\":2000,", "\"mass_kg\":2000,\"mass\\u005fkg\":-5,", 0, "field 'mass_kg' repeats",
     NULL},
    {"\"k\":5}", "\"k\":5,\"k\":5}", 0, "field 'wheels[0].k' repeats", NULL},
    /* content after the value */
    {NULL, " garbage", 0, "found 'g'; allowed: nothing but whitespace after the top-level value",
     NULL},
    {NULL, "{}", 0, "found '{'", "one JSON text per file"},
    {NULL, "\0xyz", 4, "found a NUL byte", NULL},
    {NULL, "\n\t\r ", 0, NULL, NULL}, /* trailing whitespace is fine: see json_strictness */
    /* numbers */
    {"\"mass_kg\":2000", "\"mass_kg\":08663", 0, "(field 'mass_kg'): a number with a leading zero",
     "write 8663, not 08663"},
    {"\"F_sum_N\":1500", "\"F_sum_N\":-01", 0, "leading zero", NULL},
    {"\"F_sum_N\":1500", "\"F_sum_N\":00", 0, "leading zero", NULL},
    {"\"F_sum_N\":1500", "\"F_sum_N\":+1", 0, "a number starting with '+'", NULL},
    {"\"F_sum_N\":1500", "\"F_sum_N\":.5", 0, "a number starting with '.'", NULL},
    {"\"F_sum_N\":1500", "\"F_sum_N\":1.", 0, "a digit after the decimal point", NULL},
    {"\"F_sum_N\":1500", "\"F_sum_N\":1.e3", 0, "a digit after the decimal point", NULL},
    {"\"F_sum_N\":1500", "\"F_sum_N\":1e", 0, "a digit in the exponent", NULL},
    {"\"F_sum_N\":1500", "\"F_sum_N\":1e+", 0, "a digit in the exponent", NULL},
    {"\"F_sum_N\":1500", "\"F_sum_N\":-", 0, "a digit after '-'", NULL},
    {"\"F_sum_N\":1500", "\"F_sum_N\":0x10", 0, "found 'x'; allowed: ',' or '}'", NULL},
    {"\"F_sum_N\":1500", "\"F_sum_N\":1.5.5", 0, "found '.'", NULL},
    {"\"F_sum_N\":1500", "\"F_sum_N\":NaN", 0, "NaN and Infinity are not JSON numbers", NULL},
    {"\"F_sum_N\":1500", "\"F_sum_N\":nan", 0, "NaN and Infinity are not JSON numbers", NULL},
    {"\"F_sum_N\":1500", "\"F_sum_N\":Infinity", 0, "NaN and Infinity", NULL},
    {"\"F_sum_N\":1500", "\"F_sum_N\":-Infinity", 0, "NaN and Infinity", NULL},
    {"\"F_sum_N\":1500", "\"F_sum_N\":inf", 0, "NaN and Infinity", NULL},
    {"\"F_sum_N\":1500", "\"F_sum_N\":1e400", 0, "the number 1e400 overflows to infinity", NULL},
    {"\"F_sum_N\":1500", "\"F_sum_N\":-1e400", 0, "overflows to infinity", NULL},
    {"\"F_sum_N\":1500", "\"F_sum_N\":1e-400", 0, "the number 1e-400 underflows to zero", NULL},
    /* what JavaScript or JSON5 would allow */
    {"{\"name\"", "// vehicle\n{\"name\"", 0, "'/' (JSON has no comments)", NULL},
    {"\"mass_kg\"", "/* m */\"mass_kg\"", 0, "JSON has no comments", NULL},
    {"\"name\":\"t\"", "'name':'t'", 0, "a single quote (JSON strings use double quotes)", NULL},
    {"\"name\":\"t\"", "name:\"t\"", 0, "found 'n'; allowed: a key in double quotes", NULL},
    {"\"k\":5}", "\"k\":5,}", 0, "found '}'; allowed: a key in double quotes", NULL},
    {"}]}", "},]}", 0, "found ']'; allowed: a JSON value", NULL},
    {"\"F_sum_N\":1500", "\"F_sum_N\":TRUE", 0, "found 'T'", NULL},
    {"\"F_sum_N\":1500", "\"F_sum_N\":nul", 0, "found 'n'", NULL},
    {"\"F_sum_N\":1500", "\"F_sum_N\":nullx", 0, "found 'x'", NULL},
    /* whitespace is space, tab, LF, CR only; no byte order mark */
    {"{\"name\"", "{\x0b\"name\"", 0, "found the byte 0x0B", NULL},
    {"{\"name\"", "{\x0c\"name\"", 0, "found the byte 0x0C", NULL},
    {"{\"name\"", "{\x01\"name\"", 0, "found the byte 0x01", NULL},
    {"{\"name\"", "{\xc2\xa0\"name\"", 0, "found the byte 0xC2", NULL}, /* no-break space */
    {"{\"name\"", "\xef\xbb\xbf{\"name\"", 0, "a UTF-8 byte order mark", NULL},
    /* strings: control characters, escapes, UTF-8 */
    {"\"name\":\"t\"", "\"name\":\"a\tb\"", 0, "(field 'name'): the control character 0x09 inside",
     "escape it"},
    {"\"name\":\"t\"", "\"name\":\"a\nb\"", 0, "the control character 0x0A", NULL},
    {"\"name\":\"t\"", "\"name\":\"\x1b[2J\"", 0, "the control character 0x1B", NULL},
    {"\"name\":\"t\"", "\"name\":\"a\0b\"", 12, "a NUL byte inside a string", NULL},
    {"\"name\":\"t\"", "\"name\":\"\\u0000\"", 0, "\\u0000 (a NUL character) in a string", NULL},
    {"\"name\":\"t\"", "\"name\":\"\\ud800\"", 0, "\\uD800 is a high surrogate without a low one",
     NULL},
    {"\"name\":\"t\"", "\"name\":\"\\ud800\\u0041\"", 0, "high surrogate without a low one", NULL},
    {"\"name\":\"t\"", "\"name\":\"\\udc00\"", 0, "\\uDC00 is a lone low surrogate", NULL},
    {"\"name\":\"t\"", "\"name\":\"\\u12\"", 0, "\\u needs four hexadecimal digits", NULL},
    {"\"name\":\"t\"", "\"name\":\"\\x41\"", 0, "an unknown escape", NULL},
    {"\"name\":\"t\"", "\"name\":\"\\'\"", 0, "an unknown escape", NULL},
    {"\"name\":\"t\"", "\"name\":\"\xff\"", 0, "the byte 0xFF is not valid UTF-8", NULL},
    {"\"name\":\"t\"", "\"name\":\"\x80\"", 0, "the byte 0x80 is not valid UTF-8", NULL},
    {"\"name\":\"t\"", "\"name\":\"\xc0\xaf\"", 0, "the byte 0xC0 is not valid UTF-8", NULL},
    {"\"name\":\"t\"", "\"name\":\"\xe0\x80\xaf\"", 0, "0xE0 is not valid UTF-8", NULL},
    {"\"name\":\"t\"", "\"name\":\"\xed\xa0\x80\"", 0, "0xED is not valid UTF-8", NULL},
    {"\"name\":\"t\"", "\"name\":\"\xf4\x90\x80\x80\"", 0, "0xF4 is not valid UTF-8", NULL},
    {"\"name\":\"t\"", "\"name\":\"\xe2\x82\"", 0, "0xE2 is not valid UTF-8", NULL},
    {"\"name\":\"t\"", "\"name\":\"\xf8\x88\x80\x80\x80\"", 0, "0xF8 is not valid UTF-8", NULL},
};

static void json_beyond_rfc8259_is_refused(void **state)
{
    (void)state;
    for (size_t c = 0; c < sizeof json_cases / sizeof json_cases[0]; ++c) {
        const json_case *k = &json_cases[c];
        char text[2048], err[VDS_ERRMSG_LEN];
        const size_t len = edit(text, sizeof text, k->from, k->to, k->to_len ? k->to_len : strlen(k->to));
        const vds_status st = parse_vehicle(text, len, err);
        if (!k->n1) {
            if (st != VDS_OK)
                fail_msg("case %zu: rejected: %s", c, err);
            continue;
        }
        if (st != VDS_ERR_INPUT)
            fail_msg("case %zu (%s): status %d, message \"%s\"", c, k->n1, st, err);
        assert_message(err, "cars/t.json", k->n1, k->n2);
        /* the terrain reader shares the pass */
        vds_vehicle_spec veh;
        vds_terrain_spec t;
        assert_int_equal(vds_vehicle_preset("paper-4x4", &veh), VDS_OK);
        assert_int_equal(vds_terrain_parse_buffer(text, len, "t.json", &veh, &t, err),
                         VDS_ERR_INPUT);
        assert_message(err, "t.json", k->n1, k->n2);
    }
}

/* Incomplete texts, places given by line and column, nesting depth, the empty text. */
static void json_places_and_limits(void **state)
{
    (void)state;
    char err[VDS_ERRMSG_LEN];
    const char *const multi = "{\n  \"mass_kg\": 2000,\n  \"u_fd\": 08\n}";
    assert_int_equal(parse_vehicle(multi, strlen(multi), err), VDS_ERR_INPUT);
    assert_message(err, "cars/t.json", "not valid JSON at line 3, column 11 (field 'u_fd')", NULL);
    static const struct {
        const char *text, *needle;
    } cut[] = {
        {"", "not valid JSON: the text is empty; allowed: one JSON object"},
        {" \n\t\r ", "the text is empty"},
        {"{\"mass_kg\":", "line 1, column 12 (field 'mass_kg'): found the end of the text"},
        {"{\"name\":\"abc", "line 1, column 9 (field 'name'): the string that starts here has no"},
        {"{\"mass_kg\":1", "line 1, column 1: the object that starts here has no closing '}'"},
        {"{\"w\":[1,2", "line 1, column 6 (field 'w'): the array that starts here has no closing"},
        {"{\"a\" 1}", "found '1'; allowed: ':' after the key"},
        {"{\"w\":[1 2]}", "found '2'; allowed: ',' or ']' after an element"},
    };
    for (size_t c = 0; c < sizeof cut / sizeof cut[0]; ++c) {
        assert_int_equal(parse_vehicle(cut[c].text, strlen(cut[c].text), err), VDS_ERR_INPUT);
        assert_message(err, "cars/t.json", cut[c].needle, NULL);
    }
    /* 64 levels pass the JSON check (the reader then names the unknown key), 65 do not */
    for (int depth = 63; depth <= 64; ++depth) {
        char deep[512];
        int n = snprintf(deep, sizeof deep, "{\"x\":");
        for (int i = 0; i < depth; ++i)
            deep[n++] = '[';
        for (int i = 0; i < depth; ++i)
            deep[n++] = ']';
        deep[n++] = '}';
        deep[n] = '\0';
        assert_int_equal(parse_vehicle(deep, (size_t)n, err), VDS_ERR_INPUT);
        if (depth == 63)
            assert_message(err, "cars/t.json", "field 'x': unknown key", NULL);
        else
            assert_message(err, "cars/t.json", "nesting deeper than 64 objects and arrays", NULL);
    }
    /* a number may be long, but not longer than 400 characters */
    char num[600] = "{\"F\":0.";
    for (int i = 0; i < 390; ++i)
        strcat(num, "0");
    strcat(num, "1}");
    num[5] = '1'; /* 1.000...01: about 1, 393 characters */
    assert_int_equal(parse_vehicle(num, strlen(num), err), VDS_ERR_INPUT);
    assert_message(err, "cars/t.json", "field 'F': unknown key", NULL); /* 393 characters */
    memmove(num + 7 + 20, num + 7, strlen(num + 7) + 1);
    memset(num + 7, '0', 20);
    assert_int_equal(parse_vehicle(num, strlen(num), err), VDS_ERR_INPUT);
    assert_message(err, "cars/t.json", "a number of 413 characters; allowed: at most 400", NULL);
}

/* What RFC 8259 allows passes the check: every escape, UTF-8, exponents, -0, a denormal. The
 * reader then complains about the key only, with the key escaped. */
static void valid_json_passes_the_check(void **state)
{
    (void)state;
    char err[VDS_ERRMSG_LEN];
    const char *const escapes =
        "{\"x\\\"\\\\\\/\\b\\f\\n\\r\\t\\u00e9\\ud83d\\ude00\xc3\xa9\xe2\x82\xac\xf0\x9f\x98\x80\":"
        "[-0, 0, 0e0, 1E+2, 0.5e-3, -1.25E-7, 5e-324, 1.7976931348623157e308, true, false, null,"
        " {}, [], \"\"]}";
    assert_int_equal(parse_vehicle(escapes, strlen(escapes), err), VDS_ERR_INPUT);
    assert_message(err, "cars/t.json",
                   "field 'x\\\"\\\\/\\x08\\x0C\\n\\r\\t\\xC3\\xA9\\xF0\\x9F\\x98\\x80\\xC3\\xA9"
                   "\\xE2\\x82\\xAC", "unknown key");
    /* an escaped name that is plain after unescaping is accepted */
    char text[2048];
    const char *esc_name = "\"na\\u006de\":\"\\u0074\"";
    size_t len = edit(text, sizeof text, "\"name\":\"t\"", esc_name, strlen(esc_name));
    vds_vehicle_spec v;
    assert_int_equal(vds_vehicle_parse_buffer(text, len, "cars/t.json", &v, err), VDS_OK);
    assert_string_equal(v.name, "t");
    /* a NUL-terminated text and its length give the same answer */
    assert_int_equal(vds_vehicle_parse(base, "cars/t.json", &v, err), VDS_OK);
    assert_int_equal(vds_vehicle_parse_buffer(base, strlen(base), "cars/t.json", &v, err), VDS_OK);
    /* a buffer need not end with a NUL: only len bytes are read */
    char *heap = malloc(strlen(base));
    memcpy(heap, base, strlen(base));
    assert_int_equal(vds_vehicle_parse_buffer(heap, strlen(base), "cars/t.json", &v, err), VDS_OK);
    free(heap);
}

/* ---- 4. names -------------------------------------------------------------------------------- */

/* The injection of issue 10: a name that closes a gnuplot string and calls system(). */
#define PAYLOAD "x\\\"\\nsystem(\\\"touch PWNED\\\")\\nset title \\\""

static const char *const terrain_base =
    "{\"name\":\"nsl\",\"mu_px\":{\"process\":\"constant\",\"value\":0.5,"
    "\"patches\":[{\"from_m\":1,\"to_m\":2,\"value\":0.1,\"wheels\":[\"FL\"]}]},"
    "\"radius_factor\":{\"process\":\"constant\",\"value\":1}}";

static vds_status parse_terrain_edit(const char *from, const char *to, char *err)
{
    char text[2048];
    const char *at = strstr(terrain_base, from);
    assert_non_null(at);
    snprintf(text, sizeof text, "%.*s%s%s", (int)(at - terrain_base), terrain_base, to,
             at + strlen(from));
    vds_vehicle_spec veh;
    vds_terrain_spec t;
    assert_int_equal(vds_vehicle_preset("paper-4x4", &veh), VDS_OK);
    return vds_terrain_parse(text, "terrains/t.json", &veh, &t, err);
}

static void vehicle_edit_fails(const char *from, const char *to, const char *n1, const char *n2)
{
    char text[2048], err[VDS_ERRMSG_LEN];
    const size_t len = edit(text, sizeof text, from, to, strlen(to));
    if (parse_vehicle(text, len, err) != VDS_ERR_INPUT)
        fail_msg("accepted: %s", to);
    assert_message(err, "cars/t.json", n1, n2);
}

static void vehicle_edit_passes(const char *from, const char *to)
{
    char text[2048], err[VDS_ERRMSG_LEN];
    const size_t len = edit(text, sizeof text, from, to, strlen(to));
    if (parse_vehicle(text, len, err) != VDS_OK)
        fail_msg("rejected %s: %s", to, err);
}

static void names_have_a_character_set(void **state)
{
    (void)state;
    char err[VDS_ERRMSG_LEN];
    /* the payload as a terrain name, a vehicle name and a wheel name */
    assert_int_equal(parse_terrain_edit("\"name\":\"nsl\"", "\"name\":\"" PAYLOAD "\"", err),
                     VDS_ERR_INPUT);
    assert_message(err, "terrains/t.json",
                   "field 'name': value \"x\\\"\\nsystem(\\\"touch PWNED\\\")\\nset title \\\"\" "
                   "has the character '\\\"' (byte 0x22) at position 2",
                   "allowed: 1 to 63 of A-Z a-z 0-9 space _ . , ( ) + -");
    vehicle_edit_fails("\"name\":\"t\"", "\"name\":\"" PAYLOAD "\"", "field 'name': value \"x\\\"",
                       "allowed: 1 to 63 of");
    vehicle_edit_fails("\"name\":\"FL\"", "\"name\":\"" PAYLOAD "\"",
                       "field 'wheels[0].name': value \"x\\\"", "allowed: 1 to 31 of A-Z a-z 0-9 _ . -");
    /* every other character that means something to a shell, gnuplot, CSV, HTML or Markdown */
    static const char *const bad_wheel[] = {"F L", "F,L", "F;L", "F'L", "F`L", "F$L", "F<L",
                                            "F>L", "F&L", "F|L", "F(L", "F*L", "F#L", "F\\\\L",
                                            "F/L", "F\\u007fL", "F\\u00e9L", "F\\u001b[31mL"};
    for (size_t k = 0; k < sizeof bad_wheel / sizeof bad_wheel[0]; ++k) {
        char to[64];
        snprintf(to, sizeof to, "\"name\":\"%s\"", bad_wheel[k]);
        vehicle_edit_fails("\"name\":\"FL\"", to, "field 'wheels[0].name'", "has the character");
    }
    static const char *const bad_title[] = {"a\\\"b", "a'b", "a\\\\b", "a;b", "a$b", "a`b",
                                            "a<b>",  "a&b", "a|b",    "a#b", "a*b", "a\\tb",
                                            "a\\nb", "a\\u007fb", "\\u00e9", "a\\u001b]0;x\\u0007"};
    for (size_t k = 0; k < sizeof bad_title / sizeof bad_title[0]; ++k) {
        char to[64];
        snprintf(to, sizeof to, "\"name\":\"%s\"", bad_title[k]);
        vehicle_edit_fails("\"name\":\"t\"", to, "field 'name'", "has the character");
        assert_int_equal(parse_terrain_edit("\"name\":\"nsl\"", to, err), VDS_ERR_INPUT);
        assert_message(err, "terrains/t.json", "field 'name'", "has the character");
    }
    /* lengths: 1..31 for wheels, 1..63 for vehicles and terrains */
    char to[200], name[80];
    memset(name, 'W', 31);
    name[31] = '\0';
    snprintf(to, sizeof to, "\"name\":\"%s\"", name);
    vehicle_edit_passes("\"name\":\"FL\"", to);
    snprintf(to, sizeof to, "\"name\":\"%sW\"", name);
    vehicle_edit_fails("\"name\":\"FL\"", to, "has 32 characters; allowed: 1 to 31", NULL);
    vehicle_edit_fails("\"name\":\"FL\"", "\"name\":\"\"", "field 'wheels[0].name'",
                       "has 0 characters; allowed: 1 to 31");
    memset(name, 'V', 63);
    name[63] = '\0';
    snprintf(to, sizeof to, "\"name\":\"%s\"", name);
    vehicle_edit_passes("\"name\":\"t\"", to);
    assert_int_equal(parse_terrain_edit("\"name\":\"nsl\"", to, err), VDS_OK);
    snprintf(to, sizeof to, "\"name\":\"%sV\"", name);
    vehicle_edit_fails("\"name\":\"t\"", to, "has 64 characters; allowed: 1 to 63", NULL);
    assert_int_equal(parse_terrain_edit("\"name\":\"nsl\"", to, err), VDS_ERR_INPUT);
    assert_message(err, "terrains/t.json", "has 64 characters", NULL);
    vehicle_edit_passes("\"name\":\"t\"", "\"name\":\"Paper 4x4, v2 (test) +load_1.5-x\"");
    vehicle_edit_passes("\"name\":\"FL\"", "\"name\":\"Front_left-1.a\"");
}

/* Values, keys and sources from files are escaped in messages: no terminal sequence gets out. */
static void messages_escape_what_they_print(void **state)
{
    (void)state;
    char err[VDS_ERRMSG_LEN];
    vehicle_edit_fails("\"mass_kg\":2000", "\"\\u001b]0;owned\\u0007\":1",
                       "field '\\x1B]0;owned\\x07': unknown key", NULL);
    vehicle_edit_fails("\"side\":\"center\"", "\"side\":\"\\u001b[2J\"",
                       "field 'wheels[0].side': value \"\\x1B[2J\"", "allowed: \"left\"");
    vehicle_edit_fails("\"side\":\"center\"", "\"side\":\"verylongverylongverylong\"",
                       "value \"verylongverylongv", "allowed: 1 to 15");
    vehicle_edit_fails("\"k\":5}", "\"k\":5,\"traction_law\":\"\\u001b\"}",
                       "field 'wheels[0].traction_law': value \"\\x1B\"", "allowed: \"exponential\"");
    assert_int_equal(
        parse_terrain_edit("\"wheels\":[\"FL\"]", "\"wheels\":[\"\\u001b[31mFL\"]", err),
        VDS_ERR_INPUT);
    assert_message(err, "terrains/t.json", "value \\x1B[31mFL is not a wheel of vehicle paper-4x4",
                   "allowed: FL, FR, RL, RR");
    assert_int_equal(parse_terrain_edit("\"constant\",\"value\":0.5",
                                        "\"\\u009b\\u001b\",\"value\":0.5", err), VDS_ERR_INPUT);
    assert_message(err, "terrains/t.json", "field 'mu_px.process': value \"\\xC2\\x9B\\x1B\"",
                   NULL);
    /* a long value is cut */
    char to[1400] = "\"side\":\"";
    for (int i = 0; i < 200; ++i)
        strcat(to, "\\u001b");
    strcat(to, "\"");
    vehicle_edit_fails("\"side\":\"center\"", to, "...\"", NULL);
    /* the source itself */
    vds_vehicle_spec v;
    assert_int_equal(vds_vehicle_parse("{", "evil\x1b[31m\n.json", &v, err), VDS_ERR_INPUT);
    assert_message(err, "evil\\x1B[31m\\n.json", "not valid JSON", NULL);
    char longsrc[400];
    memset(longsrc, 'p', sizeof longsrc - 1);
    longsrc[sizeof longsrc - 1] = '\0';
    assert_int_equal(vds_vehicle_parse("{", longsrc, &v, err), VDS_ERR_INPUT);
    assert_non_null(strstr(err, "ppp...: not valid JSON"));
    /* and the path of a file that does not exist */
    assert_int_equal(vds_vehicle_read_file("/nonexistent/\x1b[2J.json", &v, err), VDS_ERR_IO);
    assert_message(err, "/nonexistent/\\x1B[2J.json", "cannot open the file", NULL);
}

/* ---- NULL arguments -------------------------------------------------------------------------- */

static void null_arguments_are_invalid(void **state)
{
    (void)state;
    char err[VDS_ERRMSG_LEN];
    vds_vehicle_spec v;
    vds_terrain_spec t;
    assert_int_equal(vds_vehicle_preset("paper-4x4", &v), VDS_OK);
    const char *f = VDS_SOURCE_DIR "/data/nsl.json";
    assert_int_equal(vds_vehicle_parse(NULL, "s", &v, err), VDS_ERR_INVALID);
    assert_non_null(strstr(err, "a NULL argument"));
    assert_int_equal(vds_vehicle_parse(base, NULL, &v, err), VDS_ERR_INVALID);
    assert_int_equal(vds_vehicle_parse(base, "s", NULL, err), VDS_ERR_INVALID);
    assert_int_equal(vds_vehicle_parse(base, "s", &v, NULL), VDS_ERR_INVALID);
    assert_int_equal(vds_vehicle_parse_buffer(NULL, 3, "s", &v, err), VDS_ERR_INVALID);
    assert_int_equal(vds_vehicle_parse_buffer(base, 3, NULL, &v, err), VDS_ERR_INVALID);
    assert_int_equal(vds_vehicle_parse_buffer(base, 3, "s", NULL, err), VDS_ERR_INVALID);
    assert_int_equal(vds_vehicle_parse_buffer(base, 3, "s", &v, NULL), VDS_ERR_INVALID);
    assert_int_equal(vds_vehicle_read_file(NULL, &v, err), VDS_ERR_INVALID);
    assert_int_equal(vds_vehicle_read_file(f, NULL, err), VDS_ERR_INVALID);
    assert_int_equal(vds_vehicle_read_file(f, &v, NULL), VDS_ERR_INVALID);
    assert_int_equal(vds_vehicle_preset("paper-4x4", &v), VDS_OK);
    assert_int_equal(vds_terrain_parse(NULL, "s", &v, &t, err), VDS_ERR_INVALID);
    assert_int_equal(vds_terrain_parse(terrain_base, NULL, &v, &t, err), VDS_ERR_INVALID);
    assert_int_equal(vds_terrain_parse(terrain_base, "s", NULL, &t, err), VDS_ERR_INVALID);
    assert_int_equal(vds_terrain_parse(terrain_base, "s", &v, NULL, err), VDS_ERR_INVALID);
    assert_int_equal(vds_terrain_parse(terrain_base, "s", &v, &t, NULL), VDS_ERR_INVALID);
    assert_int_equal(vds_terrain_parse_buffer(NULL, 2, "s", &v, &t, err), VDS_ERR_INVALID);
    assert_int_equal(vds_terrain_parse_buffer(terrain_base, 2, NULL, &v, &t, err), VDS_ERR_INVALID);
    assert_int_equal(vds_terrain_parse_buffer(terrain_base, 2, "s", NULL, &t, err), VDS_ERR_INVALID);
    assert_int_equal(vds_terrain_parse_buffer(terrain_base, 2, "s", &v, NULL, err), VDS_ERR_INVALID);
    assert_int_equal(vds_terrain_parse_buffer(terrain_base, 2, "s", &v, &t, NULL), VDS_ERR_INVALID);
    assert_int_equal(vds_terrain_read_file(NULL, &v, &t, err), VDS_ERR_INVALID);
    assert_int_equal(vds_terrain_read_file(f, NULL, &t, err), VDS_ERR_INVALID);
    assert_int_equal(vds_terrain_read_file(f, &v, NULL, err), VDS_ERR_INVALID);
    assert_int_equal(vds_terrain_read_file(f, &v, &t, NULL), VDS_ERR_INVALID);
    assert_int_equal(vds_terrain_read_file(f, &v, &t, err), VDS_OK);
    /* a vehicle that is not valid (here: 40 wheels) is refused before its wheels are used */
    v.model.n = 40;
    assert_int_equal(vds_terrain_parse(terrain_base, "s", &v, &t, err), VDS_ERR_INVALID);
    assert_message(err, "s", "the vehicle given to vds_terrain_parse is not valid", NULL);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(fifo_returns_at_once),
        cmocka_unit_test(devices_directories_sockets_are_refused),
        cmocka_unit_test(missing_and_unreadable_files_give_the_reason),
        cmocka_unit_test(size_is_checked_before_reading),
        cmocka_unit_test(nul_byte_in_a_file_is_refused),
        cmocka_unit_test(json_beyond_rfc8259_is_refused),
        cmocka_unit_test(json_places_and_limits),
        cmocka_unit_test(valid_json_passes_the_check),
        cmocka_unit_test(names_have_a_character_set),
        cmocka_unit_test(messages_escape_what_they_print),
        cmocka_unit_test(null_arguments_are_invalid),
    };
    return cmocka_run_group_tests(tests, make_dir, remove_dir);
}
