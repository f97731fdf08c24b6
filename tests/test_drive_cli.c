/* `vds drive` end to end: JSON keys, CSV files, exit codes, thread independence. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

typedef struct {
    int code;
    char out[1 << 17];
    char err[4096];
} run_result;

static char tmp_dir[64];

static const char *tmp(const char *name)
{
    static char ring[4][256];
    static int k = 0;
    k = (k + 1) % 4;
    snprintf(ring[k], sizeof ring[k], "%s/%s", tmp_dir, name);
    return ring[k];
}

/* Runs `vds drive ARGS`, capturing stdout, stderr and the exit code. */
static void drive(run_result *r, const char *fmt, ...)
{
    char args[1024], cmd[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(args, sizeof args, fmt, ap);
    va_end(ap);
    snprintf(cmd, sizeof cmd, "'%s' drive %s 2>'%s'", VDS_BINARY, args, tmp("stderr"));
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    const size_t n = fread(r->out, 1, sizeof r->out - 1, p);
    r->out[n] = '\0';
    const int status = pclose(p);
    r->code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    FILE *e = fopen(tmp("stderr"), "r");
    assert_non_null(e);
    const size_t m = fread(r->err, 1, sizeof r->err - 1, e);
    r->err[m] = '\0';
    fclose(e);
}

static const char *const metric_keys[] = {
    "V_mean_m_s", "eta_mean", "energy_Wh_per_km", "slip_power_loss_mean_W",
    "circulating_power_mean_W", "stuck_events", "time_s", "path_rms_m", "energy_balance_error",
    "V_steady_m_s", "motor_power_mean_W", "lateral_power_loss_mean_W", "distance_m"};

/* Every documented key under drivelines.NAME, finite; the mode says what it holds equal. */
static void json_keys(void **state)
{
    (void)state;
    static run_result r;
    drive(&r, "--distance 40 --course circle:10 --json --quiet");
    assert_int_equal(r.code, 0);
    cJSON *o = cJSON_Parse(r.out);
    assert_non_null(o);
    const cJSON *mode = cJSON_GetObjectItemCaseSensitive(o, "mode");
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(mode, "name")->valuestring, "fixed-omega0");
    assert_non_null(strstr(cJSON_GetObjectItemCaseSensitive(mode, "holds_equal")->valuestring,
                           "omega_0"));
    assert_close(cJSON_GetObjectItemCaseSensitive(o, "V_a_star_m_s")->valuedouble, 4.4705, 1e-9);
    const cJSON *dl = cJSON_GetObjectItemCaseSensitive(o, "drivelines");
    const char *names[] = {"open", "locked", "lsd", "tcs", "ev-torque", "ev-slip", "vds-oracle"};
    for (size_t k = 0; k < 7; ++k) {
        const cJSON *d = cJSON_GetObjectItemCaseSensitive(dl, names[k]);
        if (!d)
            fail_msg("no drivelines.%s", names[k]);
        for (size_t j = 0; j < sizeof metric_keys / sizeof metric_keys[0]; ++j) {
            const cJSON *v = cJSON_GetObjectItemCaseSensitive(d, metric_keys[j]);
            if (!cJSON_IsNumber(v) || !isfinite(v->valuedouble))
                fail_msg("drivelines.%s.%s missing or not a number", names[k], metric_keys[j]);
        }
        assert_true(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(d, "completed")));
    }
    cJSON_Delete(o);
}

/* The time series: one file, a driveline column, every state; no "nan" anywhere. */
static void series_csv(void **state)
{
    (void)state;
    static run_result r;
    drive(&r, "--distance 20 --drivelines tcs,vds-oracle --csv '%s' --csv-every 0.05 --quiet "
              "--no-steady", tmp("series.csv"));
    assert_int_equal(r.code, 0);
    FILE *f = fopen(tmp("series.csv"), "r");
    assert_non_null(f);
    static char line[1 << 14];
    assert_non_null(fgets(line, sizeof line, f));
    assert_true(strncmp(line, "driveline,mode,t_s,s_m,X_m", 26) == 0);
    assert_non_null(strstr(line, "RR_brake_N_m"));
    size_t rows = 0, tcs = 0;
    while (fgets(line, sizeof line, f)) {
        ++rows;
        tcs += strncmp(line, "tcs,fixed-omega0,", 17) == 0;
        if (strstr(line, "nan") || strstr(line, "inf"))
            fail_msg("row %zu: %s", rows, line);
    }
    fclose(f);
    assert_true(tcs > 50 && rows > 2 * tcs - 10);
    unlink(tmp("series.csv"));
}

/* No cell of the series prints "-0": on a circle the lateral forces start at -0 (the
 * reproduction of a hostile-input review), and so may other columns. */
static void series_csv_has_no_negative_zero(void **state)
{
    (void)state;
    static run_result r;
    drive(&r, "--distance 10 --no-steady --course circle:12 --csv '%s' --csv-every 0.001 "
              "--drivelines open,tcs,vds --quiet --json", tmp("circle.csv"));
    assert_int_equal(r.code, 0);
    for (const char *p = strstr(r.out, "-0"); p; p = strstr(p + 1, "-0"))
        if (!(p[2] == '.' || p[2] == 'e' || (p[2] >= '0' && p[2] <= '9')))
            fail_msg("the JSON prints -0: %.40s", p);
    FILE *f = fopen(tmp("circle.csv"), "r");
    assert_non_null(f);
    static char line[1 << 14];
    size_t rows = 0;
    assert_non_null(fgets(line, sizeof line, f));
    while (fgets(line, sizeof line, f)) {
        ++rows;
        for (char *cell = line; cell; cell = strchr(cell, ',') ? strchr(cell, ',') + 1 : NULL)
            if (cell[0] == '-') {
                char *end;
                const double v = strtod(cell, &end);
                if (v == 0.0)
                    fail_msg("row %zu has a negative zero: %.60s", rows, cell);
            }
    }
    fclose(f);
    assert_true(rows > 3 * 2000); /* 10 m at up to 4.5 m/s, a row per ms, three drivelines */
    unlink(tmp("circle.csv"));
}

/* Monte Carlo prints the same bytes on 1 and 2 threads; its CSV has a row per run and driveline. */
static void monte_carlo_threads(void **state)
{
    (void)state;
    static run_result a, b;
    drive(&a, "--distance 25 --drivelines open,locked --runs 3 --threads 1 --json --quiet "
              "--no-steady --csv '%s'", tmp("runs.csv"));
    drive(&b, "--distance 25 --drivelines open,locked --runs 3 --threads 2 --json --quiet "
              "--no-steady");
    assert_int_equal(a.code, 0);
    assert_int_equal(b.code, 0);
    assert_string_equal(a.out, b.out);
    cJSON *o = cJSON_Parse(a.out);
    const cJSON *mc = cJSON_GetObjectItemCaseSensitive(o, "monte_carlo");
    assert_string_equal(cJSON_GetObjectItemCaseSensitive(mc, "paired_reference")->valuestring, "locked");
    const cJSON *open = cJSON_GetObjectItemCaseSensitive(
        cJSON_GetObjectItemCaseSensitive(mc, "drivelines"), "open");
    const cJSON *V = cJSON_GetObjectItemCaseSensitive(open, "V_mean_m_s");
    assert_true(cJSON_GetObjectItemCaseSensitive(V, "ci95_lo")->valuedouble <
                cJSON_GetObjectItemCaseSensitive(V, "mean")->valuedouble);
    cJSON_Delete(o);
    FILE *f = fopen(tmp("runs.csv"), "r");
    assert_non_null(f);
    char line[2048];
    int rows = 0;
    while (fgets(line, sizeof line, f))
        ++rows;
    fclose(f);
    assert_int_equal(rows, 1 + 3 * 2);
    unlink(tmp("runs.csv"));
}

/* Exit codes and messages that name the option or field. */
static void errors(void **state)
{
    (void)state;
    static run_result r;
    struct {
        const char *args;
        int code;
        const char *needle;
    } cases[] = {
        {"--mode speed", 1, "--speed"},
        {"--speed 3", 1, "--mode speed"},
        {"--mode power:0", 1, "power:P"},
        {"--mode fast", 1, "fixed-omega0, speed, power:P"},
        {"--drivelines open,warp", 1, "vds-oracle"},
        {"--course circle:0.5", 1, "2 <= R"},
        {"--dt 0.1", 1, "--dt"},
        {"--distance 2e5", 1, "--distance"},
        {"--csv-every 0.0001 --dt 0.001", 1, "--csv-every"},
        {"--bogus 1", 1, "--bogus"},
        {"--vehicle '" VDS_SOURCE_DIR "/data/example-6x6.json'", 2, "dynamics.sigma_x_m"},
        {"--course /nonexistent/course.json", 4, "/nonexistent/course.json"},
        {"--terrain-preset moon", 1, "moon"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        drive(&r, "%s --quiet", cases[k].args);
        if (r.code != cases[k].code || !strstr(r.err, cases[k].needle))
            fail_msg("'%s': exit %d (want %d), message '%s' (want '%s')", cases[k].args, r.code,
                     cases[k].code, r.err, cases[k].needle);
    }
    FILE *f = fopen(tmp("course.json"), "w");
    fputs("{\"curvature\": [{\"s_m\": 0, \"kappa_1_m\": 0.1}], \"radius\": 3}", f);
    fclose(f);
    drive(&r, "--course '%s' --quiet", tmp("course.json"));
    assert_int_equal(r.code, 2);
    assert_non_null(strstr(r.err, "radius"));
    drive(&r, "--help");
    assert_int_equal(r.code, 0);
    assert_non_null(strstr(r.out, "usage: vds drive"));
}

static void write_file(const char *path, const char *text, size_t len)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    assert_int_equal(fwrite(text, 1, len, f), len);
    assert_int_equal(fclose(f), 0);
}

/* The message of a bad vehicle or course file names the file by its path (the library's
 * drive-preparation messages name the vehicle, its course message "course file"). */
static void errors_name_the_file(void **state)
{
    (void)state;
    static run_result r;
    static char text[1 << 14];
    /* a course file with a NUL byte */
    static const char nul[] = "{\"curvature\": [{\"s_m\": 0, \"kappa_1_m\": 0}]}\0 ";
    write_file(tmp("nul course.json"), nul, sizeof nul - 1);
    drive(&r, "--course '%s' --distance 1 --quiet", tmp("nul course.json"));
    assert_int_equal(r.code, 2);
    char want[512];
    snprintf(want, sizeof want, "vds drive: option --course: %s: holds a NUL byte; allowed: JSON "
             "text", tmp("nul course.json"));
    if (!strstr(r.err, want))
        fail_msg("want '%s', got '%s'", want, r.err);
    /* the paper's vehicle with a negative resistance, which vds drive refuses */
    FILE *f = fopen(VDS_SOURCE_DIR "/data/paper-4x4-ev.json", "rb");
    assert_non_null(f);
    const size_t n = fread(text, 1, sizeof text - 1, f);
    fclose(f);
    text[n] = '\0';
    char *F = strstr(text, "13828.239");
    assert_non_null(F);
    memcpy(F, "-100     ", 9);
    write_file(tmp("F_sum.json"), text, n);
    drive(&r, "--vehicle '%s' --distance 1 --quiet", tmp("F_sum.json"));
    assert_int_equal(r.code, 2);
    snprintf(want, sizeof want, "vds drive: %s: vehicle paper-4x4-ev: field 'F_sum_N': value -100",
             tmp("F_sum.json"));
    if (!strstr(r.err, want))
        fail_msg("want '%s', got '%s'", want, r.err);
    /* no resistance in speed mode: refused when the run starts, the file named too */
    memcpy(F, "0        ", 9);
    write_file(tmp("F_sum0.json"), text, n);
    drive(&r, "--vehicle '%s' --mode speed --speed 3 --distance 1 --quiet", tmp("F_sum0.json"));
    assert_int_equal(r.code, 1);
    snprintf(want, sizeof want, "vds drive: %s: vehicle paper-4x4-ev: resistance F_sum_N 0 N",
             tmp("F_sum0.json"));
    if (!strstr(r.err, want))
        fail_msg("want '%s', got '%s'", want, r.err);
    /* two wheels on one axle: nothing to steer with */
    static const char one_axle[] =
        "{\"name\":\"one-axle\",\"mass_kg\":5326.756574923547,\"g_m_s2\":9.81,\"u_fd\":4.3,"
        "\"V_a_star_m_s\":4.4705,\"resistance\":{\"F_sum_N\":13828.239},\"geometry\":{\"tread_m\":"
        "2.0,\"wheelbase_m\":3.9,\"cornering_stiffness_N_rad\":179000},\"dynamics\":{\"h_cg_m\":1.1,"
        "\"yaw_inertia_kg_m2\":14000,\"wheel_inertia_kg_m2\":12,\"sigma_x_m\":0.4,\"sigma_y_m\":0.6,"
        "\"motor_time_constant_s\":0.005,\"torque_bias_ratio\":2.5},\"wheels\":["
        "{\"name\":\"L\",\"axle\":1,\"side\":\"left\",\"R_z_N\":26127.741,\"r0_m\":0.5,"
        "\"K_x_N\":290000.0,\"mu_px\":0.5,\"k\":4.79915402,\"traction_law\":\"exponential\"},"
        "{\"name\":\"R\",\"axle\":1,\"side\":\"right\",\"R_z_N\":26127.741,\"r0_m\":0.5,"
        "\"K_x_N\":290000.0,\"mu_px\":0.5,\"k\":4.79915402,\"traction_law\":\"exponential\"}]}";
    write_file(tmp("one-axle.json"), one_axle, sizeof one_axle - 1);
    drive(&r, "--vehicle '%s' --distance 1 --quiet", tmp("one-axle.json"));
    assert_int_equal(r.code, 2);
    snprintf(want, sizeof want, "vds drive: %s: vehicle one-axle: ", tmp("one-axle.json"));
    if (!strstr(r.err, want) || !strstr(r.err, "two axles"))
        fail_msg("want '%s' and 'two axles', got '%s'", want, r.err);
}

/* The mud patch through the command line: open differentials stop in it, the VDS does not. */
static void mud_patch(void **state)
{
    (void)state;
    static run_result r;
    drive(&r, "--terrain '" VDS_SOURCE_DIR "/data/mud-patch.json' --distance 130 "
              "--drivelines open,vds-oracle --no-steady --json --quiet");
    assert_int_equal(r.code, 0);
    cJSON *o = cJSON_Parse(r.out);
    const cJSON *dl = cJSON_GetObjectItemCaseSensitive(o, "drivelines");
    const cJSON *open = cJSON_GetObjectItemCaseSensitive(dl, "open");
    const cJSON *vds = cJSON_GetObjectItemCaseSensitive(dl, "vds-oracle");
    assert_true(cJSON_IsFalse(cJSON_GetObjectItemCaseSensitive(open, "completed")));
    assert_true(cJSON_GetObjectItemCaseSensitive(open, "stuck_events")->valuedouble >= 1.0);
    assert_true(cJSON_IsTrue(cJSON_GetObjectItemCaseSensitive(vds, "completed")));
    assert_close(cJSON_GetObjectItemCaseSensitive(vds, "stuck_events")->valuedouble, 0.0, 0.0);
    cJSON_Delete(o);
}

int main(void)
{
    snprintf(tmp_dir, sizeof tmp_dir, "/tmp/vds_test_drive_cli_XXXXXX");
    if (!mkdtemp(tmp_dir))
        return 1;
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(json_keys),
        cmocka_unit_test(series_csv),
        cmocka_unit_test(series_csv_has_no_negative_zero),
        cmocka_unit_test(monte_carlo_threads),
        cmocka_unit_test(errors),
        cmocka_unit_test(errors_name_the_file),
        cmocka_unit_test(mud_patch),
    };
    const int failed = cmocka_run_group_tests(tests, NULL, NULL);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp_dir);
    if (system(cmd) != 0)
        return 1;
    return failed;
}
