/* The vds program end to end: JSON keys and values, exit codes, error messages. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include <cjson/cJSON.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>

typedef struct {
    int code;
    char out[1 << 16];
    char err[4096];
} run_result;

/* Runs `vds ARGS`, capturing stdout, stderr (through a temporary file) and the exit code. */
static void run(const char *args, run_result *r)
{
    char errfile[] = "/tmp/vds_test_cli_XXXXXX";
    const int fd = mkstemp(errfile);
    assert_true(fd >= 0);
    char cmd[2048];
    snprintf(cmd, sizeof cmd, "'%s' %s 2>'%s'", VDS_BINARY, args, errfile);
    FILE *p = popen(cmd, "r");
    assert_non_null(p);
    const size_t n = fread(r->out, 1, sizeof r->out - 1, p);
    r->out[n] = '\0';
    const int status = pclose(p);
    r->code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    FILE *e = fdopen(fd, "r");
    const size_t m = fread(r->err, 1, sizeof r->err - 1, e);
    r->err[m] = '\0';
    fclose(e);
    remove(errfile);
}

/* This run's private folder (mkdtemp in main), so that concurrent test runs never share files. */
static char tmp_dir[64];

/* A path in tmp_dir; a ring of buffers, so a few can be used in one expression. */
static const char *tmp(const char *name)
{
    static char ring[8][256];
    static int k = 0;
    k = (k + 1) % 8;
    snprintf(ring[k], sizeof ring[k], "%s/%s", tmp_dir, name);
    return ring[k];
}

/* run() with printf-style arguments. */
static void runf(run_result *r, const char *fmt, ...)
{
    char args[2048];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(args, sizeof args, fmt, ap);
    va_end(ap);
    run(args, r);
}

static void remove_tree(const char *dir)
{
    char cmd[512];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    assert_int_equal(system(cmd), 0);
}

static double num(const cJSON *o, const char *key)
{
    const cJSON *v = cJSON_GetObjectItemCaseSensitive(o, key);
    if (!cJSON_IsNumber(v))
        fail_msg("key %s missing or not a number", key);
    return v->valuedouble;
}

static void eval_json_has_the_documented_keys(void **state)
{
    (void)state;
    static run_result r;
    run("eval --preset paper-4x4 --ratios 4.3,4.3,4.3,4.3 --json", &r);
    assert_int_equal(r.code, 0);
    cJSON *o = cJSON_Parse(r.out);
    assert_non_null(o);
    assert_string_equal(cJSON_GetObjectItem(o, "status")->valuestring, "ok");
    assert_close(num(o, "eta_vmp"), 0.91714, 1e-5);
    assert_close(num(o, "s_dv"), 1.0 - num(o, "eta_vmp"), 1e-15);
    assert_close(num(o, "s_da"), 0.082857, 1e-6);
    assert_close(num(o, "r_a0"), num(o, "r_a0_star"), 1e-15);
    assert_close(num(o, "V_a_star"), 4.4705, 1e-12);
    assert_close(num(o, "V_x"), num(o, "eta_vmp") * 4.4705, 1e-12);
    const cJSON *w = cJSON_GetObjectItem(o, "wheels");
    assert_int_equal(cJSON_GetArraySize(w), 4);
    const cJSON *fl = cJSON_GetArrayItem(w, 0);
    assert_string_equal(cJSON_GetObjectItem(fl, "name")->valuestring, "FL");
    assert_close(num(fl, "u"), 4.3, 0.0);
    assert_close(num(fl, "s"), 0.086267, 1e-6);
    assert_close(num(fl, "torque"), num(fl, "F_x") * 0.5037457, 1e-9);
    assert_close(num(fl, "V_t"), 38.302829 * 0.5037457 / 4.3, 1e-5);
    (void)num(fl, "m_H");
    cJSON_Delete(o);
}

static void sweep_json_gives_table2_and_zero_forces(void **state)
{
    (void)state;
    static run_result r;
    run("sweep --case III --json", &r);
    assert_int_equal(r.code, 0);
    cJSON *o = cJSON_Parse(r.out);
    assert_non_null(o);
    const cJSON *m = cJSON_GetObjectItem(o, "optimum");
    assert_close(num(m, "eta_vmp"), 0.87981, 1e-5);
    assert_close(num(m, "u1"), 4.77390, 1e-4);
    assert_close(num(m, "u2"), 4.25610, 1e-4);
    assert_close(num(m, "s1"), 0.026857, 1e-5);
    assert_close(num(m, "s2"), 0.125907, 1e-5);
    assert_close(num(m, "s_dv"), 0.12019, 1e-5);
    assert_true(cJSON_IsArray(cJSON_GetObjectItem(o, "zero_force")));
    cJSON_Delete(o);

    run("sweep --case I --json", &r);
    assert_int_equal(r.code, 0);
    o = cJSON_Parse(r.out);
    const cJSON *z = cJSON_GetObjectItem(o, "zero_force");
    assert_int_equal(cJSON_GetArraySize(z), 2);
    double front = 0, rear = 0;
    for (int i = 0; i < 2; ++i) {
        const cJSON *e = cJSON_GetArrayItem(z, i);
        if (num(e, "axle") == 1)
            front = num(e, "u");
        else
            rear = num(e, "u");
    }
    assert_close(front, 5.13901, 1e-4);
    assert_close(rear, 2.64912, 1e-4);
    cJSON_Delete(o);
}

static void sweep_writes_csv(void **state)
{
    (void)state;
    static run_result r;
    runf(&r, "sweep --case II --points 11 --csv %s", tmp("sweep.csv"));
    assert_int_equal(r.code, 0);
    FILE *f = fopen(tmp("sweep.csv"), "r");
    assert_non_null(f);
    char line[512];
    int lines = 0;
    assert_non_null(fgets(line, sizeof line, f));
    assert_string_equal(line, "p,u1,u2,status,m_H1,m_H2,s1,s2,F1_N,F2_N,s_da,eta_vmp,s_dv\n");
    while (fgets(line, sizeof line, f)) {
        assert_non_null(strstr(line, ",ok,"));
        assert_null(strstr(line, "nan"));
        ++lines;
    }
    fclose(f);
    remove(tmp("sweep.csv"));
    assert_int_equal(lines, 11);
}

static void errors_have_messages_and_exit_codes(void **state)
{
    (void)state;
    static run_result r;
    run("eval --ratios 4.3,4.3,4.3", &r);
    assert_int_equal(r.code, 1);
    assert_non_null(strstr(r.err, "3 values given; the vehicle has 4 wheels"));
    run("eval --ratios 4.3,x,4.3,4.3", &r);
    assert_int_equal(r.code, 1);
    assert_non_null(strstr(r.err, "--ratios (item 2): value 'x' is not a finite number"));
    run("eval --ratios 4.3,-1,4.3,4.3", &r);
    assert_int_equal(r.code, 1);
    assert_non_null(strstr(r.err, "out of range"));
    run("eval --ratios 4.3,4.3,4.3,4.3 --bogus", &r);
    assert_int_equal(r.code, 1);
    assert_non_null(strstr(r.err, "unknown option '--bogus'"));
    run("eval --preset nothing --ratios 1,1,1,1", &r);
    assert_int_equal(r.code, 1);
    assert_non_null(strstr(r.err, "allowed: paper-4x4"));
    run("eval --vehicle /nonexistent.json --ratios 1,1,1,1", &r);
    assert_int_equal(r.code, 4);
    run("eval --vehicle " VDS_SOURCE_DIR "/tests/data/bad-mu.json --ratios 1,1", &r);
    assert_int_equal(r.code, 2);
    assert_non_null(strstr(r.err, "bad-mu.json: field 'wheels[1].mu_px': value -0.2"));
    run("sweep --case IV", &r);
    assert_int_equal(r.code, 1);
    assert_non_null(strstr(r.err, "allowed: I, II, III"));
    run("sweep --case I --points 2", &r);
    assert_int_equal(r.code, 1);
    run("frobnicate", &r);
    assert_int_equal(r.code, 1);
    run("--help", &r);
    assert_int_equal(r.code, 0);
    assert_non_null(strstr(r.out, "Exit codes"));
    run("eval --help", &r);
    assert_int_equal(r.code, 0);
    run("sweep --help", &r);
    assert_int_equal(r.code, 0);
}

static void immobilized_vehicle_reports_no_numbers(void **state)
{
    (void)state;
    static run_result r;
    run("eval --vehicle " VDS_SOURCE_DIR "/tests/data/stuck.json --ratios 4,4 --json", &r);
    assert_int_equal(r.code, 3);
    assert_non_null(strstr(r.err, "immobilized"));
    cJSON *o = cJSON_Parse(r.out);
    assert_non_null(o);
    assert_string_equal(cJSON_GetObjectItem(o, "status")->valuestring, "immobilized");
    assert_true(cJSON_IsNull(cJSON_GetObjectItem(o, "eta_vmp")));
    assert_true(cJSON_IsNull(cJSON_GetObjectItem(o, "V_x")));
    assert_null(strstr(r.out, "nan"));
    cJSON_Delete(o);
}

static void optimize_json_reproduces_table2_and_names_the_normalization(void **state)
{
    (void)state;
    static run_result r;
    run("optimize --vehicle " VDS_SOURCE_DIR "/data/paper-2x-axle.json --norm ratio-sum --sum 9.03 --json", &r);
    assert_int_equal(r.code, 0);
    cJSON *o = cJSON_Parse(r.out);
    assert_non_null(o);
    assert_string_equal(cJSON_GetObjectItem(o, "status")->valuestring, "ok");
    assert_string_equal(cJSON_GetObjectItem(o, "normalization")->valuestring, "ratio-sum");
    assert_close(num(o, "normalization_target"), 9.03, 1e-12);
    assert_close(num(o, "eta_vmp"), 0.87981, 1e-5);
    assert_close(num(o, "V_x"), num(o, "eta_vmp") * 4.4705, 1e-9);
    assert_true(cJSON_IsArray(cJSON_GetObjectItem(o, "active_constraints")));
    const cJSON *w = cJSON_GetObjectItem(o, "wheels");
    assert_int_equal(cJSON_GetArraySize(w), 2);
    const cJSON *front = cJSON_GetArrayItem(w, 0);
    assert_close(num(front, "u"), 4.77390, 1e-5);
    assert_close(num(front, "s"), 0.026857, 1e-6);
    assert_close(num(front, "power"), num(front, "torque") * num(front, "omega"), 1e-6);
    (void)num(front, "F_x");
    cJSON_Delete(o);

    run("optimize --norm mean-speed --mu 0.3,0.5,0.6,0.5 --json", &r);
    assert_int_equal(r.code, 0);
    o = cJSON_Parse(r.out);
    double inv = 0.0;
    w = cJSON_GetObjectItem(o, "wheels");
    for (int i = 0; i < 4; ++i)
        inv += 1.0 / num(cJSON_GetArrayItem(w, i), "u");
    assert_close(inv, 4.0 / 4.3, 1e-12);
    cJSON_Delete(o);

    run("optimize --norm none --u-min 3 --json", &r); /* every wheel at the lower bound */
    assert_int_equal(r.code, 0);
    o = cJSON_Parse(r.out);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(o, "active_constraints")), 4);
    cJSON_Delete(o);
}

static void optimize_errors(void **state)
{
    (void)state;
    static run_result r;
    run("optimize --norm rubber", &r);
    assert_int_equal(r.code, 1);
    assert_non_null(strstr(r.err, "allowed: ratio-sum, mean-speed, power, none"));
    run("optimize --no-skid --allow-skid", &r);
    assert_int_equal(r.code, 1);
    run("optimize --mu 0.5,0.5", &r);
    assert_int_equal(r.code, 1);
    run("optimize --sum 0.5 --json", &r); /* far below 4 u_min: the bounds decide */
    assert_int_equal(r.code, 0);
    assert_non_null(strstr(r.out, "\"speed_bounded\":\ttrue"));
    run("optimize --norm none --sum 3", &r);
    assert_int_equal(r.code, 1);
    run("optimize --vehicle " VDS_SOURCE_DIR "/tests/data/stuck.json --json", &r);
    assert_int_equal(r.code, 3);
    assert_null(strstr(r.out, "nan"));
    run("optimize --help", &r);
    assert_int_equal(r.code, 0);
}

static void simulate_json_keys_and_determinism(void **state)
{
    (void)state;
    static run_result r, r2;
    run("simulate --distance 30 --seed 5 --json", &r);
    assert_int_equal(r.code, 0);
    cJSON *o = cJSON_Parse(r.out);
    assert_non_null(o);
    assert_close(num(o, "seed"), 5, 0);
    assert_close(num(o, "distance"), 30, 0);
    assert_string_equal(cJSON_GetObjectItem(o, "normalization")->valuestring, "ratio-sum");
    const cJSON *dl = cJSON_GetObjectItem(o, "drivelines");
    static const char *const names[] = {"open", "locked", "vds"};
    for (int d = 0; d < 3; ++d) {
        const cJSON *s = cJSON_GetObjectItem(dl, names[d]);
        assert_non_null(s);
        assert_true(num(s, "eta_mean") > 0.5 && num(s, "eta_mean") < 1.2);
        (void)num(s, "eta_std");
        (void)num(s, "V_mean");
        (void)num(s, "immobilized_fraction");
        (void)num(s, "slip_power_loss_mean");
    }
    (void)num(o, "gain_percent");
    (void)num(o, "dF_LR_max");
    (void)num(o, "alpha_max_deg");
    cJSON_Delete(o);
    run("simulate --distance 30 --seed 5 --json", &r2);
    assert_string_equal(r.out, r2.out); /* same seed, byte-identical */

    run("simulate --distance 20 --runs 4 --threads 1 --json", &r);
    run("simulate --distance 20 --runs 4 --threads 2 --json", &r2);
    assert_int_equal(r.code, 0);
    assert_string_equal(r.out, r2.out); /* whatever the thread count */
    o = cJSON_Parse(r.out);
    const cJSON *mc = cJSON_GetObjectItem(o, "monte_carlo");
    assert_close(num(mc, "runs"), 4, 0);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(mc, "gain_ci95")), 2);
    cJSON_Delete(o);

    runf(&r, "simulate --distance 10 --csv %s --drivelines open,vds", tmp("sim.csv"));
    assert_int_equal(r.code, 0);
    FILE *f = fopen(tmp("sim.csv"), "r");
    assert_non_null(f);
    char line[8192];
    assert_non_null(fgets(line, sizeof line, f));
    assert_non_null(strstr(line, "x_m,mu_FL,r_FL"));
    assert_non_null(strstr(line, "vds_F_RR"));
    assert_null(strstr(line, "locked_"));
    int rows = 0;
    while (fgets(line, sizeof line, f))
        ++rows;
    fclose(f);
    remove(tmp("sim.csv"));
    assert_int_equal(rows, 501);
}

static void simulate_errors(void **state)
{
    (void)state;
    static run_result r;
    run("simulate --drivelines open,diesel", &r);
    assert_int_equal(r.code, 1);
    assert_non_null(strstr(r.err, "'diesel' is not allowed"));
    run("simulate --distance -5", &r);
    assert_int_equal(r.code, 1);
    run("simulate --norm none", &r);
    assert_int_equal(r.code, 1);
    run("simulate --terrain-preset sand", &r);
    assert_int_equal(r.code, 1);
    run("simulate --terrain /nonexistent.json", &r);
    assert_int_equal(r.code, 4);
    run("simulate --help", &r);
    assert_int_equal(r.code, 0);
}

static cJSON *read_json_file(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    static char buf[1 << 20];
    const size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    return cJSON_Parse(buf);
}

static int file_exists(const char *dir, const char *name)
{
    char path[512];
    snprintf(path, sizeof path, "%s/%s", dir, name);
    FILE *f = fopen(path, "rb");
    if (!f)
        return 0;
    fseek(f, 0, SEEK_END);
    const long size = ftell(f);
    fclose(f);
    return size > 0;
}

/* vds report end to end on a short course: every listed file, and the numbers are those of
 * vds sweep --json and vds simulate --json for the same inputs. */
static void report_writes_every_file_and_matches_the_commands(void **state)
{
    (void)state;
    static run_result r, s;
    char dir[256];
    snprintf(dir, sizeof dir, "%s", tmp("report"));
    runf(&r, "report --out %s --distance 20 --runs 3 --points 101", dir);
    if (r.code != 0)
        fail_msg("vds report exited %d: %s", r.code, r.err);
    assert_string_equal(r.err, ""); /* no progress: stderr is not a terminal */
    static const char *const files[] = {
        "report.md", "report.html", "report.json", "sweep-case-I.csv", "sweep-case-II.csv",
        "sweep-case-III.csv", "course-1s.csv", "course-all.csv", "monte-carlo-runs.csv"};
    for (size_t k = 0; k < sizeof files / sizeof files[0]; ++k)
        if (!file_exists(dir, files[k]))
            fail_msg("missing %s", files[k]);
    static const char *const figs[] = {
        "fig02_kinematic_discrepancy", "fig03_tire_slippage", "fig04_circumferential_force",
        "fig05_mobility_index", "fig06_velocity_loss_slippage", "fig08_peak_friction_1s",
        "fig08_peak_friction_course", "fig09_rolling_radius_1s", "fig09_rolling_radius_course",
        "fig10_open_forces_slippage_1s", "fig10_open_forces_slippage_course",
        "fig11_vds_forces_slippage_1s", "fig11_vds_forces_slippage_course",
        "fig12_mobility_index_1s", "fig12_mobility_index_course", "fig13_velocity_1s",
        "fig13_velocity_course"};
    for (size_t k = 0; k < sizeof figs / sizeof figs[0]; ++k) {
        static const char *const ext[] = {".gp", ".png", ".svg"};
        for (int e = 0; e < 3; ++e) {
            char name[128];
            snprintf(name, sizeof name, "%s%s", figs[k], ext[e]);
            if (!file_exists(dir, name))
                fail_msg("missing %s", name);
        }
    }
    cJSON *rep = read_json_file(tmp("report/report.json"));
    assert_non_null(rep);
    static const char *const cases[] = {"I", "II", "III"};
    for (int c = 0; c < 3; ++c) {
        char args[128];
        snprintf(args, sizeof args, "sweep --case %s --points 101 --json", cases[c]);
        run(args, &s);
        assert_int_equal(s.code, 0);
        cJSON *sw = cJSON_Parse(s.out);
        const cJSON *in_report = cJSON_GetObjectItem(cJSON_GetObjectItem(rep, "sweeps"), cases[c]);
        assert_true(cJSON_Compare(sw, in_report, 1));
        cJSON_Delete(sw);
    }
    run("simulate --distance 20 --json", &s);
    assert_int_equal(s.code, 0);
    cJSON *sim = cJSON_Parse(s.out);
    assert_true(cJSON_Compare(sim, cJSON_GetObjectItem(rep, "simulation"), 1));
    run("simulate --distance 20 --runs 3 --json", &s);
    cJSON *mc = cJSON_Parse(s.out);
    assert_true(cJSON_Compare(cJSON_GetObjectItem(mc, "monte_carlo"), cJSON_GetObjectItem(rep, "monte_carlo"), 1));
    cJSON_Delete(mc);
    run("simulate --distance 20 --norm mean-speed --drivelines open,vds --json", &s);
    mc = cJSON_Parse(s.out);
    assert_true(cJSON_Compare(cJSON_GetObjectItem(mc, "drivelines"),
                              cJSON_GetObjectItem(cJSON_GetObjectItem(cJSON_GetObjectItem(rep, "normalizations"), "mean-speed"), "drivelines"), 1));
    cJSON_Delete(mc);

    /* the tables show those numbers */
    FILE *f = fopen(tmp("report/report.md"), "r");
    static char md[1 << 18];
    const size_t n = fread(md, 1, sizeof md - 1, f);
    md[n] = '\0';
    fclose(f);
    const cJSON *opt = cJSON_GetObjectItem(cJSON_GetObjectItem(cJSON_GetObjectItem(rep, "sweeps"), "III"), "optimum");
    char expect[64];
    snprintf(expect, sizeof expect, "| eta_vmp^max | 0.880 | %.5f |", num(opt, "eta_vmp"));
    assert_non_null(strstr(md, expect));
    snprintf(expect, sizeof expect, "| u_1^mo | 4.774 | %.5f |", num(opt, "u1"));
    assert_non_null(strstr(md, expect));
    const cJSON *open = cJSON_GetObjectItem(cJSON_GetObjectItem(sim, "drivelines"), "open");
    snprintf(expect, sizeof expect, "| 0.8972 | %.6f |", num(open, "eta_mean"));
    assert_non_null(strstr(md, expect));
    snprintf(expect, sizeof expect, "| 16.61 | %.4f |", num(sim, "gain_percent"));
    assert_non_null(strstr(md, expect));
    cJSON_Delete(sim);
    cJSON_Delete(rep);
    /* the HTML is self-contained: figures inline */
    f = fopen(tmp("report/report.html"), "r");
    static char html[1 << 21];
    const size_t m = fread(html, 1, sizeof html - 1, f);
    html[m] = '\0';
    fclose(f);
    assert_non_null(strstr(html, "<svg"));
    assert_null(strstr(html, "<img"));
    assert_null(strstr(html, "nan"));
    remove_tree(dir);
}

static void report_without_figures_and_errors(void **state)
{
    (void)state;
    static run_result r;
    char dir[256];
    snprintf(dir, sizeof dir, "%s", tmp("report2"));
    runf(&r, "report --out %s --distance 5 --runs 1 --no-figures --quiet", dir);
    assert_int_equal(r.code, 0);
    assert_true(file_exists(dir, "fig05_mobility_index.gp"));
    assert_false(file_exists(dir, "fig05_mobility_index.png"));
    assert_true(file_exists(dir, "report.html"));
    remove_tree(dir);
    run("report --out /proc/vds-cannot-write", &r);
    assert_int_equal(r.code, 4);
    assert_non_null(strstr(r.err, "cannot create the folder"));
    run("report --runs 0", &r);
    assert_int_equal(r.code, 1);
}

/* A vehicle with six driven wheels on three axles, motor limits and Eq. (2) parts: every command
 * works on it, and the optimizer honours the normalization and the motor limits. */
static void six_wheel_vehicle_through_every_command(void **state)
{
    (void)state;
    static run_result r;
    const char *veh = "--vehicle " VDS_SOURCE_DIR "/data/example-6x6.json";
    char args[512];
    snprintf(args, sizeof args, "eval %s --ratios 5.1,5.1,5.1,5.1,5.1,5.1 --json", veh);
    run(args, &r);
    assert_int_equal(r.code, 0);
    cJSON *o = cJSON_Parse(r.out);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(o, "wheels")), 6);
    /* Eq. (2): 0.12 sum R_z + m g sin(3 deg) */
    assert_close(num(o, "F_sum"), 0.12 * 142200.0 + 14500.0 * 9.81 * sin(3.0 * 3.14159265358979323846 / 180.0), 1e-6);
    cJSON_Delete(o);
    for (int k = 0; k < 3; ++k) {
        static const char *const norms[] = {"ratio-sum", "mean-speed", "power"};
        snprintf(args, sizeof args, "optimize %s --norm %s --json", veh, norms[k]);
        run(args, &r);
        assert_int_equal(r.code, 0);
        o = cJSON_Parse(r.out);
        const cJSON *w = cJSON_GetObjectItem(o, "wheels");
        double sum_u = 0.0, sum_inv = 0.0, sum_P = 0.0;
        for (int i = 0; i < 6; ++i) {
            const cJSON *e = cJSON_GetArrayItem(w, i);
            sum_u += num(e, "u");
            sum_inv += 1.0 / num(e, "u");
            sum_P += num(e, "power");
            assert_true(num(e, "torque") <= 9000.0 * (1 + 1e-12));
            assert_true(num(e, "omega") <= 60.0 * (1 + 1e-12));
            assert_true(num(e, "power") <= 90000.0 * (1 + 1e-12));
            assert_true(num(e, "F_x") >= 0.0);
        }
        const double target = num(o, "normalization_target");
        assert_close(k == 0 ? sum_u : k == 1 ? sum_inv : sum_P, target, 1e-9 * target);
        cJSON_Delete(o);
    }
    snprintf(args, sizeof args, "sweep %s --case III --json", veh);
    run(args, &r);
    assert_int_equal(r.code, 0);
    snprintf(args, sizeof args, "simulate %s --distance 20 --terrain %s/data/mud-patch.json --json",
             veh, VDS_SOURCE_DIR);
    run(args, &r);
    assert_int_equal(r.code, 0);
    o = cJSON_Parse(r.out);
    const cJSON *open = cJSON_GetObjectItem(cJSON_GetObjectItem(o, "drivelines"), "open");
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(open, "dF_LR_max_per_axle")), 3);
    cJSON_Delete(o);
    char dir[256];
    snprintf(dir, sizeof dir, "%s", tmp("report6"));
    runf(&r, "report %s --out %s --distance 10 --runs 2 --quiet", veh, dir);
    assert_int_equal(r.code, 0);
    assert_true(file_exists(dir, "fig11_vds_forces_slippage_1s.png"));
    remove_tree(dir);
}

/* Seed ranges run separately (as an array job on a cluster would) and concatenated give the same
 * per-run rows as one run over all seeds. */
static void monte_carlo_splits_across_invocations(void **state)
{
    (void)state;
    static run_result r;
    runf(&r, "simulate --distance 8 --runs 4 --seed 21 --csv %s", tmp("mc_all.csv"));
    assert_int_equal(r.code, 0);
    runf(&r, "simulate --distance 8 --runs 2 --seed 21 --threads 1 --csv %s", tmp("mc_a.csv"));
    assert_int_equal(r.code, 0);
    runf(&r, "simulate --distance 8 --runs 2 --seed 23 --threads 2 --csv %s", tmp("mc_b.csv"));
    assert_int_equal(r.code, 0);
    static char all[8192], a[4096], b[4096];
    FILE *f = fopen(tmp("mc_all.csv"), "r");
    all[fread(all, 1, sizeof all - 1, f)] = '\0';
    fclose(f);
    f = fopen(tmp("mc_a.csv"), "r");
    a[fread(a, 1, sizeof a - 1, f)] = '\0';
    fclose(f);
    f = fopen(tmp("mc_b.csv"), "r");
    b[fread(b, 1, sizeof b - 1, f)] = '\0';
    fclose(f);
    const char *b_rows = strchr(b, '\n') + 1; /* without its header */
    char joined[8192];
    snprintf(joined, sizeof joined, "%s%s", a, b_rows);
    assert_string_equal(joined, all);
    remove(tmp("mc_all.csv"));
    remove(tmp("mc_a.csv"));
    remove(tmp("mc_b.csv"));
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(eval_json_has_the_documented_keys),
        cmocka_unit_test(sweep_json_gives_table2_and_zero_forces),
        cmocka_unit_test(sweep_writes_csv),
        cmocka_unit_test(errors_have_messages_and_exit_codes),
        cmocka_unit_test(immobilized_vehicle_reports_no_numbers),
        cmocka_unit_test(optimize_json_reproduces_table2_and_names_the_normalization),
        cmocka_unit_test(optimize_errors),
        cmocka_unit_test(simulate_json_keys_and_determinism),
        cmocka_unit_test(simulate_errors),
        cmocka_unit_test(report_writes_every_file_and_matches_the_commands),
        cmocka_unit_test(report_without_figures_and_errors),
        cmocka_unit_test(six_wheel_vehicle_through_every_command),
        cmocka_unit_test(monte_carlo_splits_across_invocations),
    };
    snprintf(tmp_dir, sizeof tmp_dir, "/tmp/vds_test_cli_XXXXXX");
    if (!mkdtemp(tmp_dir)) {
        perror("mkdtemp");
        return 1;
    }
    const int failed = cmocka_run_group_tests(tests, NULL, NULL);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", tmp_dir);
    if (system(cmd) != 0)
        return 1;
    return failed;
}
