/* The vds program end to end: JSON keys and values, exit codes, error messages. */
#define _POSIX_C_SOURCE 200809L
#include "test_util.h"

#include <cjson/cJSON.h>
#include <dirent.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include "vds/driveline.h"
#include "vds/paper_reference.h"
#include "vds/simulate.h"
#include "vds/vehicle_file.h"

typedef struct {
    int code;
    char out[1 << 16];
    char err[4096];
} run_result;

/* Runs the shell command line `line` (its stdout captured, stderr through a temporary file). */
static void run_line(const char *line, run_result *r)
{
    char errfile[] = "/tmp/vds_test_cli_XXXXXX";
    const int fd = mkstemp(errfile);
    assert_true(fd >= 0);
    char cmd[8192];
    snprintf(cmd, sizeof cmd, "%s 2>'%s'", line, errfile);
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

/* Runs `vds ARGS`, capturing stdout, stderr and the exit code. */
static void run(const char *args, run_result *r)
{
    char line[6144];
    snprintf(line, sizeof line, "'%s' %s", VDS_BINARY, args);
    run_line(line, r);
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
    char args[6000];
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

/* What a JSON number may differ from the double it was printed from (cJSON: 1 DBL_EPSILON). */
#define ULPS(x) (2.5e-16 * fabs(x))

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
    assert_close(num(o, "schema_version"), 2, 0);
    assert_string_equal(cJSON_GetObjectItem(o, "driveline")->valuestring, "ratios");
    assert_close(num(o, "r_a0_m"), num(o, "r_a0_star_m"), 1e-15);
    assert_close(num(o, "V_a_star_m_s"), vds_paper(VDS_PAPER_V_A_STAR), 1e-12);
    assert_close(num(o, "V_x_m_s"), num(o, "eta_vmp") * vds_paper(VDS_PAPER_V_A_STAR), 1e-12);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(o, "warnings")), 0);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(o, "motor_limits_exceeded")), 0);
    const cJSON *w = cJSON_GetObjectItem(o, "wheels");
    assert_int_equal(cJSON_GetArraySize(w), 4);
    const cJSON *fl = cJSON_GetArrayItem(w, 0);
    assert_string_equal(cJSON_GetObjectItem(fl, "name")->valuestring, "FL");
    assert_close(num(fl, "u"), 4.3, 0.0);
    assert_close(num(fl, "s"), 0.086267, 1e-6);
    assert_close(num(fl, "torque_N_m"), num(fl, "F_x_N") * 0.5037457, 1e-9);
    assert_close(num(fl, "V_t_m_s"), 38.302829 * 0.5037457 / 4.3, 1e-5);
    assert_close(num(fl, "power_W"), num(fl, "torque_N_m") * num(fl, "omega_rad_s"), 1e-9);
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
        if (num(e, "group") == 1)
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
    assert_string_equal(line, "p,u1,u2,status,u_axle1,m_H_axle1,s_axle1,F_axle1_N,u_axle2,"
                              "m_H_axle2,s_axle2,F_axle2_N,m_H_group1,s_group1,F_group1_N,"
                              "m_H_group2,s_group2,F_group2_N,s_da,eta_vmp,s_dv\n");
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
    assert_true(cJSON_IsNull(cJSON_GetObjectItem(o, "V_x_m_s")));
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
    assert_close(num(o, "V_x_m_s"), num(o, "eta_vmp") * vds_paper(VDS_PAPER_V_A_STAR), 1e-9);
    assert_true(cJSON_IsArray(cJSON_GetObjectItem(o, "active_constraints")));
    const cJSON *w = cJSON_GetObjectItem(o, "wheels");
    assert_int_equal(cJSON_GetArraySize(w), 2);
    const cJSON *front = cJSON_GetArrayItem(w, 0);
    assert_close(num(front, "u"), 4.77390, 1e-5);
    assert_close(num(front, "s"), 0.026857, 1e-6);
    assert_close(num(front, "power_W"), num(front, "torque_N_m") * num(front, "omega_rad_s"), 1e-6);
    (void)num(front, "F_x_N");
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
    run("optimize --norm ratio-sum --sum 0.5 --json", &r); /* far below 4 u_min: the bounds decide */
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

/* The gains of simulate --json: the library's, and stated with what is held equal. */
static void assert_gains(const cJSON *o, const vds_sim_result *lib)
{
    const vds_sim_gain *g[3] = {&lib->over_open, &lib->over_locked, &lib->over_equal_slip};
    static const char *const key[3] = {"gain_over_open_percent", "gain_over_locked_percent",
                                       "gain_over_equal_slip_percent"};
    static const char *const obj[3] = {"over_open", "over_locked", "over_equal_slip"};
    const cJSON *gains = cJSON_GetObjectItem(o, "gains");
    for (int k = 0; k < 3; ++k) {
        assert_true(g[k]->steps > 0);
        assert_close(num(o, key[k]), g[k]->gain_percent, ULPS(g[k]->gain_percent));
        const cJSON *e = cJSON_GetObjectItem(gains, obj[k]);
        assert_close(num(e, "steps"), (double)g[k]->steps, 0.0);
        assert_close(num(e, "eta_base_mean"), g[k]->eta_base, ULPS(g[k]->eta_base));
        assert_close(num(e, "eta_vds_mean"), g[k]->eta, ULPS(g[k]->eta));
        assert_close(num(e, "gain_V_percent"), g[k]->gain_V_percent, ULPS(g[k]->gain_V_percent) + 1e-13);
        /* the gain is the ratio of the paired means */
        assert_close(g[k]->gain_percent, 100.0 * (g[k]->eta / g[k]->eta_base - 1.0), 1e-12);
        const cJSON *held = cJSON_GetObjectItem(e, "held_equal");
        assert_true(cJSON_IsString(held));
        assert_non_null(strstr(held->valuestring, "omega_0"));
    }
}

static void simulate_json_keys_and_determinism(void **state)
{
    (void)state;
    static run_result r, r2;
    vds_vehicle_spec veh;
    vds_terrain_spec ter;
    assert_int_equal(vds_vehicle_preset("paper-4x4", &veh), VDS_OK);
    assert_int_equal(vds_terrain_preset("nsl", &ter), 0);
    static const char *const norms[3] = {"", "--norm mean-speed", "--norm ratio-sum"};
    static const vds_normalization lib_norm[3] = {VDS_NORM_POWER, VDS_NORM_MEAN_SPEED,
                                                  VDS_NORM_RATIO_SUM};
    static const char *const held[3] = {"wheel power", "mean wheel speed", "ratio sum"};
    for (int k = 0; k < 3; ++k) {
        runf(&r, "simulate --distance 30 --seed 5 --json %s", norms[k]);
        assert_int_equal(r.code, 0);
        cJSON *o = cJSON_Parse(r.out);
        assert_non_null(o);
        assert_close(num(o, "schema_version"), 2, 0);
        assert_close(num(o, "seed"), 5, 0);
        assert_close(num(o, "distance_m"), 30, 0);
        assert_string_equal(cJSON_GetObjectItem(o, "normalization")->valuestring,
                            vds_normalization_name(lib_norm[k])); /* power is the default */
        /* every number is the library's own for the same course: vds_simulate in this process */
        vds_sim_config cfg = vds_sim_config_default();
        cfg.distance_m = 30.0;
        cfg.seed = 5;
        cfg.norm = lib_norm[k];
        vds_sim_result lib;
        assert_int_equal(vds_simulate(&veh, &ter, &cfg, &lib), 0);
        assert_close(num(o, "steps"), (double)lib.n_points, 0.0);
        assert_close(num(o, "V_a_star_m_s"), vds_paper(VDS_PAPER_V_A_STAR), 1e-12);
        assert_close(num(o, "omega_0_rad_s"), veh.model.omega0_rad_s, ULPS(veh.model.omega0_rad_s));
        const cJSON *dl = cJSON_GetObjectItem(o, "drivelines");
        int shown = 0;
        for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
            const cJSON *x = cJSON_GetObjectItem(dl, vds_driveline_name(d));
            const vds_sim_stats *st = &lib.stats[d];
            if (st->steps == 0) {
                assert_null(x); /* only those simulated */
                continue;
            }
            assert_non_null(x);
            ++shown;
            /* cJSON prints 15 digits when they give the double back within one DBL_EPSILON */
            assert_close(num(x, "eta_mean"), st->eta_mean, ULPS(st->eta_mean));
            assert_close(num(x, "eta_std"), st->eta_std, ULPS(st->eta_std));
            assert_close(num(x, "eta_min"), st->eta_min, ULPS(st->eta_min));
            assert_close(num(x, "V_mean_m_s"), st->V_mean, ULPS(st->V_mean));
            assert_close(num(x, "immobilized_fraction"), st->immobilized_fraction, ULPS(1.0));
            assert_close(num(x, "motor_limited_fraction"), st->motor_limited_fraction, ULPS(1.0));
            assert_close(num(x, "slip_power_loss_mean_W"), st->slip_power_loss_mean_W,
                         ULPS(st->slip_power_loss_mean_W));
            assert_close(num(x, "power_mean_W"), st->power_mean_W, ULPS(st->power_mean_W));
            assert_close(num(x, "dF_LR_max_N"), st->dF_LR_max_all_N, ULPS(st->dF_LR_max_all_N));
            assert_close(num(x, "alpha_max_deg"), st->alpha_max_deg, ULPS(st->alpha_max_deg));
            assert_close(num(x, "alpha_yaw_deg"), st->alpha_yaw_deg, ULPS(st->alpha_yaw_deg));
            assert_close(num(x, "yaw_moment_max_N_m"), st->yaw_moment_max_N_m,
                         ULPS(st->yaw_moment_max_N_m));
            assert_close(num(x, "V_mean_m_s"), num(x, "eta_mean") * vds_paper(VDS_PAPER_V_A_STAR),
                         1e-12);
            assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(x, "dF_LR_max_per_axle_N")), 2);
            /* Eq. (31) both ways (docs/model.md): B_t 2 m, l_2 3.9 m, C_alpha 179 000 N/rad */
            if (st->mobile > 0) {
                const double deg = 180.0 / 3.14159265358979323846;
                assert_close(num(x, "alpha_max_deg"),
                             0.5 * 2.0 * num(x, "dF_LR_max_N") / (4.0 * 179000.0 * 3.9) * deg, 1e-12);
                assert_close(num(x, "alpha_yaw_deg"),
                             num(x, "yaw_moment_max_N_m") / (2.0 * 179000.0 * 3.9) * deg, 1e-12);
                /* the couples of the two axles: at most their largest differences together */
                const cJSON *pa = cJSON_GetObjectItem(x, "dF_LR_max_per_axle_N");
                assert_true(num(x, "yaw_moment_max_N_m") <=
                            0.5 * 2.0 * (cJSON_GetArrayItem(pa, 0)->valuedouble +
                                         cJSON_GetArrayItem(pa, 1)->valuedouble) * (1 + 1e-12));
            }
        }
        /* open, locked, equal-slip, vds, and under power the VDS at the locked power */
        assert_int_equal(shown, k == 0 ? 5 : 4);
        assert_int_equal(cJSON_GetArraySize(dl), shown);
        assert_gains(o, &lib);
        const cJSON *g = cJSON_GetObjectItem(cJSON_GetObjectItem(o, "gains"), "over_locked");
        assert_non_null(strstr(cJSON_GetObjectItem(g, "held_equal")->valuestring, held[k]));
        assert_non_null(cJSON_GetObjectItem(o, "warnings"));
        vds_sim_result_free(&lib);
        cJSON_Delete(o);
        /* the text says the same words */
        runf(&r2, "simulate --distance 30 --seed 5 %s", norms[k]);
        assert_int_equal(r2.code, 0);
        assert_non_null(strstr(r2.out, "gain over open differentials"));
        assert_non_null(strstr(r2.out, "gain over locked ratios"));
        assert_non_null(strstr(r2.out, "gain over equal slip"));
        assert_non_null(strstr(r2.out, "held equal: omega_0"));
        assert_non_null(strstr(r2.out, "VDS's largest |F_right - F_left| per axle: front axle "));
    }
    run("simulate --distance 30 --seed 5 --json", &r);
    run("simulate --distance 30 --seed 5 --json", &r2);
    assert_string_equal(r.out, r2.out); /* same seed, byte-identical */

    run("simulate --distance 20 --runs 4 --threads 1 --json", &r);
    run("simulate --distance 20 --runs 4 --threads 2 --json", &r2);
    assert_int_equal(r.code, 0);
    assert_string_equal(r.out, r2.out); /* whatever the thread count */
    cJSON *o = cJSON_Parse(r.out);
    const cJSON *mc = cJSON_GetObjectItem(o, "monte_carlo");
    assert_close(num(mc, "runs"), 4, 0);
    {
        vds_sim_config cfg = vds_sim_config_default();
        cfg.distance_m = 20.0;
        vds_sim_result runs[4];
        vds_mc_summary lib;
        assert_int_equal(vds_monte_carlo(&veh, &ter, &cfg, 4, 1, runs, &lib, NULL, NULL), VDS_OK);
        const vds_mc_interval *iv[3] = {&lib.gain_over_open, &lib.gain_over_locked,
                                        &lib.gain_over_equal_slip};
        static const char *const key[3] = {"gain_over_open_percent", "gain_over_locked_percent",
                                           "gain_over_equal_slip_percent"};
        for (int k = 0; k < 3; ++k) {
            const cJSON *e = cJSON_GetObjectItem(mc, key[k]);
            assert_close(num(e, "mean"), iv[k]->mean, ULPS(iv[k]->mean) + 1e-15);
            assert_close(num(e, "ci95_lo"), iv[k]->ci95_lo, ULPS(iv[k]->ci95_lo) + 1e-15);
            assert_close(num(e, "ci95_hi"), iv[k]->ci95_hi, ULPS(iv[k]->ci95_hi) + 1e-15);
            assert_close(num(e, "runs"), 4, 0);
        }
    }
    cJSON_Delete(o);
    run("simulate --distance 20 --runs 4", &r);
    assert_non_null(strstr(r.out, "Monte Carlo, 4 runs"));
    assert_non_null(strstr(r.out, "gain over locked ratios"));

    runf(&r, "simulate --distance 10 --csv %s --drivelines open,vds", tmp("sim.csv"));
    assert_int_equal(r.code, 0);
    FILE *f = fopen(tmp("sim.csv"), "r");
    assert_non_null(f);
    char line[8192];
    assert_non_null(fgets(line, sizeof line, f));
    assert_non_null(strstr(line, "x_m,mu_FL,r_m_FL"));
    assert_non_null(strstr(line, "vds_F_N_RR"));
    assert_non_null(strstr(line, "vds_T_N_m_RR"));
    assert_non_null(strstr(line, "vds_V_x_m_s"));
    assert_null(strstr(line, "locked_"));
    int rows = 0;
    while (fgets(line, sizeof line, f))
        ++rows;
    fclose(f);
    remove(tmp("sim.csv"));
    assert_int_equal(rows, 501);

    /* the runs CSV: one gain column per base */
    runf(&r, "simulate --distance 10 --runs 3 --csv %s", tmp("runs.csv"));
    assert_int_equal(r.code, 0);
    f = fopen(tmp("runs.csv"), "r");
    assert_non_null(f);
    assert_non_null(fgets(line, sizeof line, f));
    assert_non_null(strstr(line, ",gain_over_open_percent,gain_over_locked_percent,"
                                 "gain_over_equal_slip_percent,normalization\n"));
    assert_true(strncmp(line, "seed,open_eta_mean,", 19) == 0);
    assert_non_null(fgets(line, sizeof line, f));
    assert_non_null(strstr(line, ",power\n"));
    fclose(f);
    remove(tmp("runs.csv"));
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
    runf(&r, "report --out %s --distance 20 --runs 3 --points 101 --drive-distance 20", dir);
    if (r.code != 0)
        fail_msg("vds report exited %d: %s", r.code, r.err);
    assert_string_equal(r.err, ""); /* no progress: stderr is not a terminal */
    static const char *const files[] = {
        "report.md", "report.html", "report.json", "sweep-case-I.csv", "sweep-case-II.csv",
        "sweep-case-III.csv", "course-1s.csv", "course-envelope.csv", "monte-carlo-runs.csv"};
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
        cJSON_DeleteItemFromObject(sw, "warnings"); /* the report lists them once */
        const cJSON *in_report = cJSON_GetObjectItem(cJSON_GetObjectItem(rep, "sweeps"), cases[c]);
        assert_true(cJSON_Compare(sw, in_report, 1));
        cJSON_Delete(sw);
    }
    run("simulate --distance 20 --json", &s);
    assert_int_equal(s.code, 0);
    cJSON *sim = cJSON_Parse(s.out);
    cJSON_DeleteItemFromObject(sim, "warnings");
    assert_true(cJSON_Compare(sim, cJSON_GetObjectItem(rep, "simulation"), 1));
    run("simulate --distance 20 --runs 3 --json", &s);
    cJSON *mc = cJSON_Parse(s.out);
    assert_true(cJSON_Compare(cJSON_GetObjectItem(mc, "monte_carlo"), cJSON_GetObjectItem(rep, "monte_carlo"), 1));
    cJSON_Delete(mc);
    run("simulate --distance 20 --norm mean-speed --json", &s);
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
    char expect[128];
    const struct {
        vds_paper_id id;
        double ours;
    } shown[] = {
        {VDS_PAPER_T2_ETA_MAX, num(opt, "eta_vmp")},
        {VDS_PAPER_T2_U1, num(opt, "u1")},
        {VDS_PAPER_T3_ETA_OPEN, num(cJSON_GetObjectItem(cJSON_GetObjectItem(sim, "drivelines"), "open"), "eta_mean")},
        {VDS_PAPER_T3_GAIN, num(sim, "gain_over_open_percent")},
    };
    for (size_t k = 0; k < sizeof shown / sizeof shown[0]; ++k) {
        const vds_paper_value *p = vds_paper_entry(shown[k].id);
        snprintf(expect, sizeof expect, "| %s | %.*f | %.*f |", p->quantity, p->decimals, p->value,
                 p->decimals + 2, shown[k].ours);
        if (!strstr(md, expect))
            fail_msg("report.md lacks the row %s", expect);
    }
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
    runf(&r, "report --out %s --distance 5 --runs 1 --no-figures --quiet --no-drive", dir);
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
    assert_close(num(o, "F_sum_N"), 0.12 * 142200.0 + 14500.0 * 9.81 * sin(3.0 * 3.14159265358979323846 / 180.0), 1e-6);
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
            sum_P += num(e, "power_W");
            assert_true(num(e, "torque_N_m") <= 9000.0 * (1 + 1e-12));
            assert_true(num(e, "omega_rad_s") <= 60.0 * (1 + 1e-12));
            assert_true(num(e, "power_W") <= 90000.0 * (1 + 1e-12));
            assert_true(num(e, "F_x_N") >= 0.0);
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
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(open, "dF_LR_max_per_axle_N")), 3);
    cJSON_Delete(o);
    snprintf(args, sizeof args, "simulate %s --distance 5", veh);
    run(args, &r); /* beyond two axles: axle numbers, not front and rear */
    assert_non_null(strstr(r.out, "per axle: axle 1 "));
    assert_non_null(strstr(r.out, ", axle 3 "));
    assert_null(strstr(r.out, "front axle"));
    char dir[256];
    snprintf(dir, sizeof dir, "%s", tmp("report6"));
    runf(&r, "report %s --out %s --distance 10 --runs 2 --quiet --drive-distance 5", veh, dir);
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


/* A message of command `cmd` that contains `what`, on the first line of stderr. */
static void assert_message(const run_result *r, const char *cmd, const char *what)
{
    char prefix[64];
    snprintf(prefix, sizeof prefix, "vds %s: ", cmd);
    if (strncmp(r->err, prefix, strlen(prefix)) != 0 || !strstr(r->err, what))
        fail_msg("stderr should start with '%s' and contain '%s'; it is: %s", prefix, what, r->err);
}

/* No "-0.000" (a negative zero or a value that rounds to zero, with a sign) and no nan. */
static void assert_clean_text(const char *text)
{
    assert_null(strstr(text, "nan"));
    for (const char *p = strstr(text, "-0"); p; p = strstr(p + 1, "-0")) {
        const char *q = p + 2;
        if (*q == '.')
            ++q;
        while (*q == '0')
            ++q;
        if (!(*q >= '1' && *q <= '9') && (q > p + 2))
            fail_msg("a negative zero in: %.80s", p);
    }
}

static void stdout_errors_give_exit_4(void **state)
{
    (void)state;
    static run_result r;
    static const struct {
        const char *cmd, *args;
    } cases[] = {
        {"eval", "eval --ratios 4.3,4.3,4.3,4.3 --json"},
        {"eval", "eval --ratios 4.3,4.3,4.3,4.3"},
        {"sweep", "sweep --case III --json"},
        {"sweep", "sweep --case I"},
        {"optimize", "optimize --norm power --json"},
        {"optimize", "optimize"},
        {"simulate", "simulate --distance 5 --json"},
        {"simulate", "simulate --distance 5"},
        {"eval", "eval --help"},
        {"sweep", "sweep --help"},
        {"optimize", "optimize --help"},
        {"simulate", "simulate --help"},
        {"report", "report --help"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        char args[256];
        snprintf(args, sizeof args, "%s > /dev/full", cases[k].args);
        run(args, &r);
        if (r.code != 4)
            fail_msg("vds %s > /dev/full exited %d", cases[k].args, r.code);
        assert_message(&r, cases[k].cmd, "standard output: cannot write: No space left on device");
    }
    run("--help > /dev/full", &r);
    assert_int_equal(r.code, 4);
    assert_non_null(strstr(r.err, "vds: standard output: cannot write: No space left on device"));
    run("report --out /dev/full/x --distance 5 --runs 1 --no-figures --no-drive", &r);
    assert_int_equal(r.code, 4);
    assert_message(&r, "report", "--out");
    run("sweep --case I --csv /dev/full", &r);
    assert_int_equal(r.code, 4);
    assert_message(&r, "sweep", "/dev/full: cannot write: No space left on device");
}

/* ---- the fair study (issue 11) ------------------------------------------------------------------ */

static vds_vehicle_spec read_vehicle(const char *name)
{
    char path[512], err[VDS_ERRMSG_LEN];
    snprintf(path, sizeof path, "%s/data/%s", VDS_SOURCE_DIR, name);
    vds_vehicle_spec v;
    if (vds_vehicle_read_file(path, &v, err) != VDS_OK)
        fail_msg("%s", err);
    return v;
}

/* One wheel's JSON numbers against a state of the library. */
static void assert_wheels(const cJSON *o, const vds_state *st)
{
    const cJSON *w = cJSON_GetObjectItem(o, "wheels");
    assert_int_equal(cJSON_GetArraySize(w), (int)st->n);
    for (size_t i = 0; i < st->n; ++i) {
        const cJSON *e = cJSON_GetArrayItem(w, (int)i);
        assert_close(num(e, "u"), st->u[i], ULPS(st->u[i]));
        assert_close(num(e, "F_x_N"), st->F_x_N[i], ULPS(st->F_x_N[i]) + 1e-9);
        assert_close(num(e, "s"), st->s[i], ULPS(st->s[i]) + 1e-15);
        assert_close(num(e, "omega_rad_s"), st->omega_rad_s[i], ULPS(st->omega_rad_s[i]));
    }
}

/* --mu, --radius, --F-sum, --grade and one broadcast ratio are vds_evaluate of the edited vehicle */
static void eval_overrides_match_the_library(void **state)
{
    (void)state;
    static run_result r;
    run("eval --ratios 4.3 --mu 0.3,0.4,0.5,0.6 --radius 0.49,0.5,0.51,0.52 --F-sum 12000 "
        "--grade 5 --json", &r);
    assert_int_equal(r.code, 0);
    cJSON *o = cJSON_Parse(r.out);
    assert_non_null(o);
    vds_vehicle_spec v;
    assert_int_equal(vds_vehicle_preset("paper-4x4", &v), VDS_OK);
    const double mu[4] = {0.3, 0.4, 0.5, 0.6}, r0[4] = {0.49, 0.5, 0.51, 0.52};
    for (int i = 0; i < 4; ++i) {
        v.model.wheel[i].traction.mu_px = mu[i];
        v.model.wheel[i].r0_m = r0[i];
    }
    v.model.omega0_rad_s = vds_omega0_for_V_a_star(&v.model, v.V_a_star_m_s); /* V_a* kept */
    /* the preset's F_sum is a total (grade 0): the grade adds m g sin(5 deg) */
    v.model.F_sum_N = 12000.0 + v.mass_kg * v.g_m_s2 * sin(5.0 * 3.14159265358979323846 / 180.0);
    const double u[4] = {4.3, 4.3, 4.3, 4.3};
    vds_state st;
    assert_int_equal(vds_evaluate(&v.model, u, NULL, &st), VDS_OK);
    assert_close(num(o, "F_sum_N"), v.model.F_sum_N, ULPS(v.model.F_sum_N));
    assert_close(num(o, "grade_deg"), 5.0, 0.0);
    assert_close(num(o, "omega_0_rad_s"), v.model.omega0_rad_s, ULPS(v.model.omega0_rad_s));
    assert_close(num(o, "eta_vmp"), st.eta_vmp, ULPS(st.eta_vmp));
    assert_close(num(o, "V_x_m_s"), st.V_x_m_s, ULPS(st.V_x_m_s));
    assert_wheels(o, &st);
    cJSON_Delete(o);
    /* a vehicle with Eq. (2)'s parts: its own 3 deg are replaced */
    run("eval --vehicle " VDS_SOURCE_DIR "/data/example-6x6.json --ratios 5.1 --grade -2 --json", &r);
    assert_int_equal(r.code, 0);
    o = cJSON_Parse(r.out);
    vds_vehicle_spec six = read_vehicle("example-6x6.json");
    const double rad = 3.14159265358979323846 / 180.0;
    const double F = six.model.F_sum_N + six.mass_kg * six.g_m_s2 * (sin(-2.0 * rad) - sin(3.0 * rad));
    assert_close(num(o, "F_sum_N"), F, 1e-9 * fabs(F));
    six.model.F_sum_N = F;
    double u6[6];
    for (int i = 0; i < 6; ++i)
        u6[i] = 5.1;
    assert_int_equal(vds_evaluate(&six.model, u6, NULL, &st), VDS_OK);
    assert_close(num(o, "eta_vmp"), st.eta_vmp, 1e-14);
    cJSON_Delete(o);
    /* optimize takes the same overrides */
    run("optimize --norm mean-speed --mu 0.35 --F-sum 9000 --json", &r);
    assert_int_equal(r.code, 0);
    o = cJSON_Parse(r.out);
    assert_close(num(o, "F_sum_N"), 9000.0, 0.0);
    cJSON_Delete(o);
    run("optimize --grade 60 --F-sum 1e9", &r); /* 1e9 + m g sin(60 deg) is out of the domain */
    assert_int_equal(r.code, 1);
    assert_message(&r, "optimize", "option --grade: value 60 gives F_sum");
}

/* --driveline open|locked|vds: the library's drivelines at one instant; motor limits flagged */
static void eval_drivelines_and_motor_limits(void **state)
{
    (void)state;
    static run_result r;
    vds_vehicle_spec v;
    assert_int_equal(vds_vehicle_preset("paper-4x4", &v), VDS_OK);
    run("eval --driveline open --mu 0.45 --json", &r);
    assert_int_equal(r.code, 0);
    cJSON *o = cJSON_Parse(r.out);
    assert_string_equal(cJSON_GetObjectItem(o, "driveline")->valuestring, "open");
    vds_vehicle_spec m = v;
    for (int i = 0; i < 4; ++i)
        m.model.wheel[i].traction.mu_px = 0.45;
    vds_state st;
    assert_int_equal(vds_open_differential(&m.model, &st), VDS_OK);
    assert_close(num(o, "eta_vmp"), st.eta_vmp, ULPS(st.eta_vmp));
    assert_wheels(o, &st);
    for (int i = 1; i < 4; ++i) /* open differentials: equal torques */
        assert_close(st.torque_N_m[i], st.torque_N_m[0], 1e-9 * st.torque_N_m[0]);
    cJSON_Delete(o);
    run("eval --driveline locked --json", &r);
    assert_int_equal(r.code, 0);
    o = cJSON_Parse(r.out);
    const double u[4] = {4.3, 4.3, 4.3, 4.3};
    assert_int_equal(vds_evaluate(&v.model, u, NULL, &st), VDS_OK);
    assert_close(num(o, "eta_vmp"), st.eta_vmp, ULPS(st.eta_vmp));
    assert_wheels(o, &st);
    cJSON_Delete(o);
    run("eval --driveline vds --json", &r);
    assert_int_equal(r.code, 0);
    o = cJSON_Parse(r.out);
    assert_string_equal(cJSON_GetObjectItem(o, "normalization")->valuestring, "power");
    vds_opt_problem p;
    assert_int_equal(vds_opt_problem_for_vehicle(&v, VDS_NORM_POWER, &p), VDS_OK);
    vds_opt_result res;
    assert_int_equal(vds_optimize(&v.model, &p, NULL, &res), VDS_OK);
    assert_close(num(o, "normalization_target"), p.power_W, ULPS(p.power_W));
    assert_close(num(o, "eta_vmp"), res.state.eta_vmp, ULPS(res.state.eta_vmp));
    assert_close(num(o, "power_W"), p.power_W, 1e-9 * p.power_W); /* the budget is used up */
    cJSON_Delete(o);
    run("eval --driveline vds", &r);
    assert_non_null(strstr(r.out, "normalization     power"));

    /* beyond a wheel motor's speed: flagged, exit 3, the state printed */
    run("eval --preset paper-4x4-ev --ratios 0.5 --F-sum 1000 --json", &r);
    assert_int_equal(r.code, 3);
    assert_message(&r, "eval", "warning: wheel FL: the command is beyond its motor's speed limit "
                               "(|T| ");
    o = cJSON_Parse(r.out);
    assert_string_equal(cJSON_GetObjectItem(o, "status")->valuestring, "motor_limited");
    const cJSON *lim = cJSON_GetObjectItem(o, "motor_limits_exceeded");
    assert_int_equal(cJSON_GetArraySize(lim), 1);
    assert_string_equal(cJSON_GetArrayItem(lim, 0)->valuestring, "speed");
    const cJSON *w0 = cJSON_GetArrayItem(cJSON_GetObjectItem(o, "wheels"), 0);
    assert_true(num(w0, "omega_rad_s") > 60.0);
    assert_string_equal(cJSON_GetArrayItem(cJSON_GetObjectItem(w0, "beyond_limits"), 0)->valuestring,
                        "speed");
    assert_true(cJSON_IsNumber(cJSON_GetObjectItem(o, "eta_vmp"))); /* the traction state */
    const cJSON *warn = cJSON_GetArrayItem(cJSON_GetObjectItem(o, "warnings"), 0);
    assert_string_equal(cJSON_GetObjectItem(warn, "code")->valuestring, "motor_limit");
    cJSON_Delete(o);
    run("eval --preset paper-4x4-ev --ratios 0.5 --F-sum 1000", &r);
    assert_non_null(strstr(r.out, "status            motor_limited"));
    assert_non_null(strstr(r.out, "  speed\n"));
    run("eval --preset paper-4x4-ev --ratios 0.5", &r); /* 13.8 kN at 38 m/s: power too */
    assert_int_equal(r.code, 3);
    assert_non_null(strstr(r.err, "beyond its motor's speed and power limits"));
    assert_non_null(strstr(r.out, "  speed,power\n"));
    /* within the limits: ok */
    run("eval --preset paper-4x4-ev --ratios 4.3", &r);
    assert_int_equal(r.code, 0);
    /* the locked driveline's central motor: the four wheels' 4000 N m summed */
    run("eval --preset paper-4x4-ev --driveline locked --F-sum 35000 --json", &r);
    assert_int_equal(r.code, 3);
    o = cJSON_Parse(r.out);
    lim = cJSON_GetObjectItem(o, "motor_limits_exceeded");
    assert_string_equal(cJSON_GetArrayItem(lim, 0)->valuestring, "torque");
    double T = 0.0;
    const cJSON *ws = cJSON_GetObjectItem(o, "wheels");
    for (int i = 0; i < 4; ++i)
        T += fabs(num(cJSON_GetArrayItem(ws, i), "torque_N_m"));
    assert_true(T > 16000.0);
    cJSON_Delete(o);
    run("eval --preset paper-4x4-ev --driveline locked --F-sum 30000", &r);
    assert_int_equal(r.code, 0); /* 30 kN x 0.5 m < 16 kN m */
}

/* sweep --axles: which axles vary, and which are held, on a 6x6 and an 8x8 */
static void sweep_axle_groups_on_6x6_and_8x8(void **state)
{
    (void)state;
    static run_result r;
    run("sweep --vehicle " VDS_SOURCE_DIR "/data/example-6x6.json --case I", &r);
    assert_int_equal(r.code, 0);
    assert_non_null(strstr(r.out, "u1: axle 1; u2: axle 2; held at u_fd: axle 3"));
    run("sweep --vehicle " VDS_SOURCE_DIR "/data/example-6x6.json --case I --json", &r);
    cJSON *o = cJSON_Parse(r.out);
    const cJSON *g = cJSON_GetObjectItem(o, "axle_groups");
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(g, "held_at_u_fd")), 1);
    assert_close(cJSON_GetArrayItem(cJSON_GetObjectItem(g, "held_at_u_fd"), 0)->valuedouble, 3, 0);
    cJSON_Delete(o);
    run("sweep --vehicle " VDS_SOURCE_DIR "/data/example-6x6.json --case II --axles 1:2,3", &r);
    assert_int_equal(r.code, 0);
    assert_non_null(strstr(r.out, "u2: axles 2, 3; held at u_fd: no axle"));
    run("sweep --vehicle " VDS_SOURCE_DIR "/data/example-6x6.json --case I --axles 1:4", &r);
    assert_int_equal(r.code, 1);
    assert_message(&r, "sweep", "group 2: '4' is not an axle of the vehicle (whole numbers 1 to 3)");

    runf(&r, "sweep --vehicle %s/data/example-8x8.json --case III --axles 1,2:3,4 --points 11 "
             "--csv %s --json", VDS_SOURCE_DIR, tmp("s8.csv"));
    assert_int_equal(r.code, 0);
    o = cJSON_Parse(r.out);
    g = cJSON_GetObjectItem(o, "axle_groups");
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(g, "u1")), 2);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(g, "u2")), 2);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(g, "held_at_u_fd")), 0);
    const cJSON *z = cJSON_GetArrayItem(cJSON_GetObjectItem(o, "zero_force"), 0);
    assert_int_equal(cJSON_GetArraySize(cJSON_GetObjectItem(z, "axles")), 2);
    cJSON_Delete(o);
    /* a row of the CSV is the model with u1 on axles 1-2 and u2 on axles 3-4 */
    FILE *f = fopen(tmp("s8.csv"), "r");
    assert_non_null(f);
    char line[4096];
    assert_non_null(fgets(line, sizeof line, f));
    assert_non_null(strstr(line, "F_axle4_N,m_H_group1"));
    for (int k = 0; k < 4; ++k)
        assert_non_null(fgets(line, sizeof line, f));
    fclose(f);
    double p, u1, u2;
    assert_int_equal(sscanf(line, "%lf,%lf,%lf,", &p, &u1, &u2), 3);
    const vds_vehicle_spec v = read_vehicle("example-8x8.json");
    double u[8];
    for (int i = 0; i < 8; ++i)
        u[i] = i < 4 ? u1 : u2;
    vds_state st;
    assert_int_equal(vds_evaluate(&v.model, u, NULL, &st), VDS_OK);
    char want[64];
    snprintf(want, sizeof want, ",%.10g,%.10g,%.10g\n", st.s_da, st.eta_vmp, st.s_dv);
    if (!strstr(line, want))
        fail_msg("row %s lacks %s", line, want);
    remove(tmp("s8.csv"));
}

/* Warnings on stderr ("vds CMD: warning:") and in the JSON, with the numbers that trigger them */
static void warnings_on_stderr_and_in_json(void **state)
{
    (void)state;
    static run_result r;
    run("optimize --norm none --json", &r);
    assert_int_equal(r.code, 0);
    assert_message(&r, "optimize", "warning: --norm none: only the ratio bounds");
    cJSON *o = cJSON_Parse(r.out);
    const cJSON *w = cJSON_GetArrayItem(cJSON_GetObjectItem(o, "warnings"), 0);
    assert_string_equal(cJSON_GetObjectItem(w, "code")->valuestring, "norm_none");
    cJSON_Delete(o);
    run("optimize", &r); /* the default, equal power: nothing to say */
    assert_string_equal(r.err, "");
    /* a vehicle file with its mass in tonnes */
    const char *file = tmp("tonnes.json");
    FILE *f = fopen(file, "w");
    assert_non_null(f);
    fputs("{\"name\": \"t\", \"mass_kg\": 8.663, \"u_fd\": 4.3, \"V_a_star_m_s\": 4.4705,\n"
          " \"resistance\": {\"F_sum_N\": 13828.239}, \"wheels\": [\n"
          " {\"name\": \"F\", \"axle\": 1, \"side\": \"center\", \"R_z_N\": 32728.548, \"r0_m\": 0.5037457,"
          " \"K_x_N\": 5.8e5, \"mu_px\": 0.5, \"k\": 4.79915402},\n"
          " {\"name\": \"R\", \"axle\": 2, \"side\": \"center\", \"R_z_N\": 52255.482, \"r0_m\": 0.5,"
          " \"K_x_N\": 5.8e5, \"mu_px\": 0.5, \"k\": 4.79915402}]}\n", f);
    fclose(f);
    static const char *const cmds[] = {"eval --ratios 4.3 --json", "sweep --case I --json",
                                       "simulate --distance 2 --json", "optimize --json"};
    for (size_t k = 0; k < sizeof cmds / sizeof cmds[0]; ++k) {
        runf(&r, "%s --vehicle %s", cmds[k], file);
        assert_int_equal(r.code, 0);
        char cmd[16];
        sscanf(cmds[k], "%15s", cmd);
        assert_message(&r, cmd, "warning: the wheels' normal loads add up to 84984 N");
        assert_non_null(strstr(r.err, "mass_kg looks like tonnes"));
        o = cJSON_Parse(r.out);
        assert_non_null(o);
        const cJSON *list = cJSON_GetObjectItem(o, "warnings");
        int found = 0;
        for (int i = 0; i < cJSON_GetArraySize(list); ++i)
            found += strcmp(cJSON_GetObjectItem(cJSON_GetArrayItem(list, i), "code")->valuestring,
                            "units_mass_t") == 0;
        assert_int_equal(found, 1);
        cJSON_Delete(o);
    }
    remove(file);
    /* a driveline its motors stop, said plainly */
    run("simulate --preset paper-4x4-ev --distance 2 --F-sum 1 2>/dev/null", &r);
    assert_int_equal(r.code, 1); /* simulate has no --F-sum: the file sets the conditions */
}

/* Paper columns, the paper's scale and "(paper: ...)" only for the paper's vehicle */
static void your_vehicle_your_report(void **state)
{
    (void)state;
    static run_result r;
    run("simulate --distance 5", &r);
    assert_non_null(strstr(r.out, "(paper, Tables 3-4"));
    run("simulate --distance 5 --vehicle " VDS_SOURCE_DIR "/data/paper-4x4.json", &r);
    assert_non_null(strstr(r.out, "(paper, Tables 3-4")); /* a file equal to the preset */
    run("simulate --distance 5 --vehicle " VDS_SOURCE_DIR "/data/example-6x6.json", &r);
    assert_int_equal(r.code, 0);
    assert_null(strstr(r.out, "paper"));
    run("simulate --distance 5 --vehicle " VDS_SOURCE_DIR "/data/example-6x6.json --compare-paper", &r);
    assert_non_null(strstr(r.out, "(paper, Tables 3-4"));

    char dir[256];
    snprintf(dir, sizeof dir, "%s", tmp("report8"));
    runf(&r, "report --vehicle %s/data/example-8x8.json --axles 1,2:3,4 --out %s --distance 5 "
             "--runs 2 --points 41 --no-figures --quiet --drive-distance 5", VDS_SOURCE_DIR, dir);
    assert_int_equal(r.code, 0);
    static char md[1 << 18];
    char path[512];
    snprintf(path, sizeof path, "%s/report.md", dir);
    FILE *f = fopen(path, "r");
    assert_non_null(f);
    md[fread(md, 1, sizeof md - 1, f)] = '\0';
    fclose(f);
    assert_true(strncmp(md, "# vds report: the driveline study for vehicle example-8x8\n", 58) == 0);
    assert_null(strstr(md, "reproduced"));
    assert_null(strstr(md, "| paper |"));
    assert_null(strstr(md, "paper's scale"));
    assert_null(strstr(md, vds_paper_entry(VDS_PAPER_T3_GAIN)->quantity));
    assert_non_null(strstr(md, "## Summary\n\n- What was run: vehicle example-8x8 (8 driven wheels "
                               "on 4 axles)"));
    assert_non_null(strstr(md, "u_1 to the wheels of axles 1, 2 and u_2 to those of axles 3, 4"));
    assert_true(strstr(md, "## Summary") < strstr(md, "## The fair comparison"));
    assert_true(strstr(md, "## The fair comparison") < strstr(md, "## Mechanical driveline"));
    snprintf(path, sizeof path, "%s/report.json", dir);
    cJSON *rep = read_json_file(path);
    assert_non_null(rep);
    assert_true(cJSON_IsFalse(cJSON_GetObjectItem(rep, "paper_vehicle")));
    assert_null(cJSON_GetObjectItem(rep, "paper_comparison"));
    assert_null(cJSON_GetObjectItem(cJSON_GetObjectItem(rep, "normalizations"), "ratio-sum-paper-scale"));
    assert_close(num(rep, "schema_version"), 2, 0);
    assert_true(cJSON_GetArraySize(cJSON_GetObjectItem(rep, "summary")) >= 5);
    for (int k = 0; k < cJSON_GetArraySize(cJSON_GetObjectItem(rep, "summary")); ++k)
        assert_null(strstr(cJSON_GetArrayItem(cJSON_GetObjectItem(rep, "summary"), k)->valuestring,
                           "The paper's")); /* no comparison with the paper's vehicle */
    cJSON_Delete(rep);
    remove_tree(dir);
    /* axle-equivalent wheels have no left and right: Eq. (31) does not apply, and says so */
    runf(&r, "report --vehicle %s/data/paper-2x-axle.json --out %s --distance 5 --runs 1 "
             "--points 41 --no-figures --quiet --drive-distance 5", VDS_SOURCE_DIR, dir);
    assert_int_equal(r.code, 0);
    snprintf(path, sizeof path, "%s/report.md", dir);
    f = fopen(path, "r");
    md[fread(md, 1, sizeof md - 1, f)] = '\0';
    fclose(f);
    assert_non_null(strstr(md, "no axle has a left and a right wheel (axle-equivalent wheels), so "
                               "Eq. (31) does not apply"));
    assert_non_null(strstr(md, "| vds | 1: n/a / 2: n/a | 0 | n/a | n/a |"));
    /* no tread, wheelbase or cornering stiffness: no time-domain vehicle, and the report says why */
    assert_non_null(strstr(md, "\nNot run: vehicle paper-axle-equivalent: vds drive needs "
                               "geometry.tread_m"));
    assert_non_null(strstr(md, "- Time domain: not run (vehicle paper-axle-equivalent: vds drive "
                               "needs geometry.tread_m"));
    remove_tree(dir);
    run("simulate --distance 5 --vehicle " VDS_SOURCE_DIR "/data/paper-2x-axle.json", &r);
    assert_null(strstr(r.out, "per axle"));
    runf(&r, "report --vehicle %s/data/example-6x6.json --compare-paper --out %s --distance 5 "
             "--runs 1 --points 41 --no-figures --quiet --no-drive", VDS_SOURCE_DIR, dir);
    assert_int_equal(r.code, 0);
    snprintf(path, sizeof path, "%s/report.json", dir);
    rep = read_json_file(path);
    assert_true(cJSON_IsTrue(cJSON_GetObjectItem(rep, "paper_vehicle")));
    assert_non_null(cJSON_GetObjectItem(rep, "paper_comparison"));
    cJSON_Delete(rep);
    remove_tree(dir);
}

/* The paper's report: the title claims no reproduction it does not have, the summary leads with
 * the fair figures, and the explanation's numbers are the JSON's. */
static void the_paper_report_says_what_is_reproduced(void **state)
{
    (void)state;
    static run_result r;
    char dir[256];
    snprintf(dir, sizeof dir, "%s", tmp("reportp"));
    runf(&r, "report --out %s --distance 20 --runs 2 --points 101 --no-drive", dir);
    assert_int_equal(r.code, 0);
    char path[512];
    snprintf(path, sizeof path, "%s/report.json", dir);
    cJSON *rep = read_json_file(path);
    assert_non_null(rep);
    assert_true(cJSON_IsTrue(cJSON_GetObjectItem(rep, "paper_vehicle")));
    const char *title = cJSON_GetObjectItem(rep, "title")->valuestring;
    assert_non_null(strstr(title, "what is reproduced and what is not"));
    assert_null(strstr(title, "study reproduced"));
    const cJSON *sum = cJSON_GetObjectItem(rep, "summary");
    const char *main_result = cJSON_GetArrayItem(sum, 1)->valuestring;
    const cJSON *sim = cJSON_GetObjectItem(rep, "simulation");
    char want[256];
    snprintf(want, sizeof want, "Main result, at equal power: the VDS gains %+.2f %% over open "
             "differentials, %+.2f %% over locked ratios", num(sim, "gain_over_open_percent"),
             num(sim, "gain_over_locked_percent"));
    if (!strstr(main_result, want))
        fail_msg("summary '%s' lacks '%s'", main_result, want);
    /* the paper's Table 3 rows say they are not reproduced; Table 2's that they are */
    const cJSON *rows = cJSON_GetObjectItem(rep, "paper_comparison");
    for (int k = 0; k < cJSON_GetArraySize(rows); ++k) {
        const cJSON *e = cJSON_GetArrayItem(rows, k);
        const char *q = cJSON_GetObjectItem(e, "quantity")->valuestring;
        const int yes = cJSON_IsTrue(cJSON_GetObjectItem(e, "reproduced"));
        if (strcmp(q, vds_paper_entry(VDS_PAPER_T2_U1)->quantity) == 0)
            assert_true(yes);
        if (strcmp(q, vds_paper_entry(VDS_PAPER_T3_ETA_VDS)->quantity) == 0)
            assert_false(yes);
    }
    const cJSON *ex = cJSON_GetObjectItem(rep, "explanation");
    const cJSON *norms = cJSON_GetObjectItem(rep, "normalizations");
    const double ms_gain = num(cJSON_GetObjectItem(norms, "mean-speed"), "gain_over_open_percent");
    const cJSON *split = cJSON_GetObjectItem(ex, "split_mean_speed");
    assert_close(num(split, "redistribution"), 1.0 + ms_gain / 100.0, 1e-15);
    assert_close(num(split, "redistribution") * num(split, "remaining"), num(ex, "paper_factor"), 1e-14);
    assert_true(num(ex, "eta_cap_mean") < vds_paper(VDS_PAPER_T3_ETA_VDS));
    /* the report prints those numbers */
    static char md[1 << 18];
    snprintf(path, sizeof path, "%s/report.md", dir);
    FILE *f = fopen(path, "r");
    md[fread(md, 1, sizeof md - 1, f)] = '\0';
    fclose(f);
    snprintf(want, sizeof want, "On this course its mean is %.4f", num(ex, "eta_cap_mean"));
    assert_non_null(strstr(md, want));
    snprintf(want, sizeof want, "| equal mean wheel speed | %+.2f | %.4f | %.4f |", ms_gain,
             num(split, "redistribution"), num(split, "remaining"));
    assert_non_null(strstr(md, want));
    assert_non_null(strstr(md, "## What is reproduced, and what is not"));
    assert_non_null(strstr(md, "Table 2 (Case III optimum, Brent's method): reproduced, all 6"));
    snprintf(want, sizeof want, "| the paper prints | %.0f | %.0f |", vds_paper(VDS_PAPER_INCREASE_I),
             vds_paper(VDS_PAPER_INCREASE_II));
    assert_non_null(strstr(md, want));
    cJSON_Delete(rep);
    /* the figure scripts: envelopes and markers */
    static char gp[1 << 16];
    snprintf(path, sizeof path, "%s/fig12_mobility_index_course.gp", dir);
    f = fopen(path, "r");
    gp[fread(gp, 1, sizeof gp - 1, f)] = '\0';
    fclose(f);
    assert_non_null(strstr(gp, "course-envelope.csv"));
    assert_non_null(strstr(gp, "filledcurves"));
    assert_null(strstr(gp, "opaque"));
    snprintf(path, sizeof path, "%s/fig04_circumferential_force.gp", dir);
    f = fopen(path, "r");
    gp[fread(gp, 1, sizeof gp - 1, f)] = '\0';
    fclose(f);
    assert_non_null(strstr(gp, "zero force (case, ratio above)"));
    assert_non_null(strstr(gp, "'I 5.139'"));
    remove_tree(dir);
}

/* Every option error names the option and what is allowed, with exit code 1. */
static void option_errors_name_the_option_and_what_is_allowed(void **state)
{
    (void)state;
    static run_result r;
    static const struct {
        const char *cmd, *args, *what;
    } cases[] = {
        {"report", "report --bogus", "unknown option '--bogus'; allowed: --out, --vehicle"},
        {"report", "report --bogus=1", "unknown option '--bogus'"},
        {"eval", "eval --ratios", "option --ratios needs a value; allowed: one number per wheel"},
        {"eval", "eval --ratios --json", "option --ratios needs a value (got the option '--json')"},
        {"eval", "eval --ratios 4.3,4.3,4.3,4.3 --json=yes", "option --json takes no value (got 'yes')"},
        {"eval", "eval --ratios 4.3,4.3,4.3,4.3 --ratios 4,4,4,4", "option --ratios is given more than once"},
        {"eval", "eval --rat 4.3,4.3,4.3,4.3", "option '--rat' is abbreviated; write it in full: --ratios"},
        {"eval", "eval --ratios 4.3,4.3,4.3,4.3 extra", "unexpected argument 'extra'"},
        {"eval", "eval --ratios 4.3,4.3,4.3,4.3 -- extra", "unexpected argument 'extra'"},
        {"eval", "eval -r 4", "unknown option '-r'; options are long"},
        {"eval", "eval", "give --ratios LIST or --driveline NAME; allowed drivelines: open, locked, vds"},
        {"eval", "eval --ratios 4 --driveline open", "give --ratios or --driveline, not both"},
        {"sweep", "sweep --case I --axles 1:1", "axles 1 are in both groups"},
        {"sweep", "sweep --case I --axles 1,3:2", "group 1: '3' is not an axle of the vehicle (whole numbers 1 to 2)"},
        {"sweep", "sweep --case I --axles 12", "not two groups"},
        {"eval", "eval --ratios 4 --grade 90", "option --grade: value 90 is out of range; allowed: -89 <= value <= 89"},
        {"optimize", "optimize --F-sum x", "option --F-sum: value 'x' is not a finite number"},
        {"simulate", "simulate --sum 17", "option --sum: the power normalization"},
        {"eval", "eval --vehicle x.json --preset paper-4x4 --ratios 1,1,1,1", "give --vehicle or --preset, not both"},
        {"eval", "eval --ratios 1e-308,4.3,4.3,4.3",
         "--ratios (item 1): value 1e-308 is out of range; allowed: one number per wheel, separated by "
         "commas, or one number for every wheel; each 1e-6 <= value <= 1e6"},
        {"eval", "eval --ratios 4.3,4.3,4.3,1e999", "value 1e999 is out of range"},
        {"eval", "eval --ratios 4.3,4.3,4.3,nan", "value 'nan' is not a finite number; allowed:"},
        {"simulate", "simulate --distance 1e-320", "option --distance: value 1e-320 is out of range; allowed: 0.001 <= value <= 1e6"},
        {"simulate", "simulate --seed 4294967296", "option --seed: value '4294967296' is not allowed; allowed: a whole number from 0 to 4294967295"},
        {"simulate", "simulate --drivelines open,diesel", "'diesel' is not allowed; allowed: one or more of open, locked, equal-slip, vds"},
        {"simulate", "simulate --terrain a.json --terrain-preset nsl", "give --terrain or --terrain-preset, not both"},
        {"simulate", "simulate --norm none", "option --norm: value 'none' is not allowed; allowed: ratio-sum, mean-speed, power"},
        {"simulate", "simulate --distance 1000000 --step 0.01", "steps; allowed: at most 2e7"},
        {"optimize", "optimize --allow-skid --no-skid", "give --no-skid or --allow-skid, not both"},
        {"sweep", "sweep --case 4", "option --case: value '4' is not allowed; allowed: I, II, III"},
        {"sweep", "sweep --case I --points 2", "option --points: value '2' is not allowed; allowed: a whole number from 3 to 1e6"},
        {"report", "report --runs 0", "option --runs: value '0' is not allowed"},
        {"report", "report --quiet=1", "option --quiet takes no value"},
        {"report", "report --drive-distance 0", "option --drive-distance: value 0 is out of range; allowed: 0 < value <= 1e5"},
        {"report", "report --drive-circle 1", "option --drive-circle: value 1 is out of range; allowed: 2 <= value <= 1e6"},
        {"report", "report --drive-speed 31", "option --drive-speed: value 31 is out of range; allowed: 0.2 <= value <= 30"},
        /* below twice the 0.1 m/s stuck criterion a speed-mode run always ends stuck */
        {"report", "report --drive-speed 0.19", "option --drive-speed: value 0.19 is out of range; allowed: 0.2 <= value <= 30"},
        /* the power budget of vds drive --mode power:P, 1 <= P <= 1e7 W */
        {"report", "report --drive-power 0.5", "option --drive-power: value 0.5 is out of range; allowed: 1 <= value <= 1e7"},
        {"report", "report --drive-power 1e-300", "option --drive-power: value 1e-300 is out of range; allowed: 1 <= value <= 1e7"},
        {"report", "report --drive-power 1.1e7", "option --drive-power: value 1.1e7 is out of range; allowed: 1 <= value <= 1e7"},
        {"drive", "drive --mode speed --speed 0.1", "option --speed: value 0.1 is out of range; allowed: 0.2 <= value <= 30"},
        /* no subnormal number, with the underflow named where the range reaches zero */
        {"drive", "drive --distance 5e-324", "option --distance: value 5e-324 underflows (its magnitude is below the smallest normal double, 2.2e-308); give a value of larger magnitude; allowed: 0 < value <= 1e5"},
        {"drive", "drive --tcs-response 5e-324", "option --tcs-response: value 5e-324 underflows"},
        {"drive", "drive --latency-ms 5e-324", "option --latency-ms (item 1): value 5e-324 underflows (its magnitude is below the smallest normal double, 2.2e-308); give 0 or a value of larger magnitude; allowed: 0 <= value <= 500"},
        {"eval", "eval --ratios 4.3 --F-sum -1e-400", "option --F-sum: value -1e-400 underflows"},
        /* a list names each item once */
        {"drive", "drive --drivelines open,open", "option --drivelines: 'open' is given more than once; give each once; allowed: one or more of open, locked"},
        {"simulate", "simulate --drivelines vds,open,vds", "option --drivelines: 'vds' is given more than once"},
        {"drive", "drive --latency-ms 0,25,0", "option --latency-ms: value 0 repeats (items 1 and 3); allowed: 1 to 16 different comma-separated numbers 0 <= L <= 500 (ms)"},
        {"drive", "drive --latency-ms 25,25.0", "option --latency-ms: value 25.0 repeats (items 1 and 2)"},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        run(cases[k].args, &r);
        if (r.code != 1)
            fail_msg("vds %s exited %d: %s", cases[k].args, r.code, r.err);
        assert_message(&r, cases[k].cmd, cases[k].what);
        assert_string_equal(r.out, "");
    }
    /* flags may repeat (they mean the same), and both forms of a value work */
    run("optimize --no-skid --no-skid --norm=none --u-min=3 --json", &r);
    assert_int_equal(r.code, 0);
    /* an over-long folder: the operating system's reason, not "Success" */
    static char args[5200];
    char longdir[4200];
    memset(longdir, 'a', sizeof longdir - 1);
    longdir[sizeof longdir - 1] = '\0';
    snprintf(args, sizeof args, "report --out %s --distance 5 --runs 1 --no-figures --no-drive", longdir);
    run(args, &r);
    assert_int_equal(r.code, 4);
    assert_message(&r, "report", "option --out: 'aaaa");
    assert_non_null(strstr(r.err, "cannot create the folder: File name too long"));
    assert_null(strstr(r.err, "Success"));
}

/* The codes each command's --help lists (its "Exit codes:" section). */
static unsigned listed_exit_codes(const char *help)
{
    const char *p = strstr(help, "\nExit codes:\n");
    assert_non_null(p);
    unsigned mask = 0;
    for (p = strchr(p + 1, '\n'); p && p[1]; p = strchr(p + 1, '\n'))
        if (p[1] == ' ' && p[2] == ' ' && p[3] >= '0' && p[3] <= '9' && p[4] == ' ')
            mask |= 1u << (p[3] - '0');
    return mask;
}

static void help_lists_every_option_and_exit_code(void **state)
{
    (void)state;
    static run_result r;
    static const struct {
        const char *cmd;
        unsigned codes;
    } cases[] = {
        {"eval", 0x3f}, {"sweep", 0x3f}, {"optimize", 0x3f}, {"simulate", 0x3f}, {"report", 0x3f},
        {"drive", 0x3f},
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        char args[64];
        snprintf(args, sizeof args, "%s --help", cases[k].cmd);
        run(args, &r);
        assert_int_equal(r.code, 0);
        assert_int_equal(listed_exit_codes(r.out), cases[k].codes);
        /* every option of the usage lines has its own line with its meaning */
        const char *usage_end = strstr(r.out, "\n\n");
        assert_non_null(usage_end);
        for (const char *p = strstr(r.out, "--"); p && p < usage_end; p = strstr(p + 2, "--")) {
            char name[40], line[48];
            sscanf(p, "%39[a-z-]", name);
            snprintf(line, sizeof line, "\n  %s", name);
            if (!strstr(usage_end, line))
                fail_msg("vds %s --help: %s has no line of its own", cases[k].cmd, name);
        }
        assert_non_null(strstr(r.out, "\n  --help "));
    }
    /* the range and default of an option, as the parser enforces them */
    run("simulate --help", &r);
    assert_non_null(strstr(r.out, "--distance M"));
    assert_non_null(strstr(r.out, "allowed: 0.001 <= value <= 1e6; default 1000"));
}

/* A driveline that cannot move anywhere on the course: exit 3, the results printed, no nan. */
static void simulate_says_when_a_driveline_cannot_move(void **state)
{
    (void)state;
    static run_result r;
    run("simulate --distance 10 --norm ratio-sum --sum 1e12", &r); /* the VDS cannot meet U anywhere */
    assert_int_equal(r.code, 3);
    assert_non_null(strstr(r.err, "vds simulate: the vds driveline cannot move on this course: at "
                                  "none of its 501 steps (immobilized 0.0000, infeasible 1.0000"));
    assert_non_null(strstr(r.out, "\nvds  "));
    assert_non_null(strstr(r.out, "n/a"));
    assert_non_null(strstr(r.out, "1.0000")); /* the whole course */
    assert_clean_text(r.out);
    run("simulate --distance 10 --norm ratio-sum --sum 1e12 --json", &r);
    assert_int_equal(r.code, 3);
    cJSON *o = cJSON_Parse(r.out);
    assert_non_null(o);
    const cJSON *v = cJSON_GetObjectItem(cJSON_GetObjectItem(o, "drivelines"), "vds");
    assert_true(cJSON_IsNull(cJSON_GetObjectItem(v, "eta_mean")));
    assert_close(num(v, "immobilized_fraction") + num(v, "infeasible_fraction") +
                 num(v, "motor_limited_fraction"), 1.0, 1e-15);
    assert_true(cJSON_IsNull(cJSON_GetObjectItem(o, "gain_over_open_percent")));
    assert_true(cJSON_IsNull(cJSON_GetObjectItem(o, "gain_over_locked_percent")));
    cJSON_Delete(o);
    assert_null(strstr(r.out, "nan"));
    run("simulate --distance 10 --norm ratio-sum --sum 1e12 --runs 2", &r);
    assert_int_equal(r.code, 3);
    assert_non_null(strstr(r.err, "cannot move on this course in any run"));
    assert_clean_text(r.out);
    /* the drivelines without a budget alone move: exit 0 */
    run("simulate --distance 10 --norm ratio-sum --sum 1e12 --drivelines open,locked", &r);
    assert_int_equal(r.code, 0);
    /* one step: no standard deviation, "n/a" in text and null in JSON */
    run("simulate --distance 0.01", &r);
    assert_int_equal(r.code, 0);
    assert_non_null(strstr(r.out, "(1 steps)"));
    assert_non_null(strstr(r.out, "n/a"));
    assert_clean_text(r.out);
    run("simulate --distance 0.01 --json", &r);
    o = cJSON_Parse(r.out);
    v = cJSON_GetObjectItem(cJSON_GetObjectItem(o, "drivelines"), "open");
    assert_true(cJSON_IsNull(cJSON_GetObjectItem(v, "eta_std")));
    cJSON_Delete(o);
    assert_null(strstr(r.out, "nan"));
}

static void text_outputs_have_no_negative_zero(void **state)
{
    (void)state;
    static run_result r;
    static const char *const cases[] = {
        "eval --ratios 4.3,4.3,4.3,4.3", "eval --ratios 5.13901,5.13901,4.3,4.3",
        "optimize --norm none --u-min 3", "optimize --norm mean-speed --mu 0.3,0.5,0.6,0.5",
        "sweep --case I", "sweep --case II", "simulate --distance 5 --runs 2",
    };
    for (size_t k = 0; k < sizeof cases / sizeof cases[0]; ++k) {
        run(cases[k], &r);
        assert_int_equal(r.code, 0);
        assert_clean_text(r.out);
    }
}

static int count_prefixed(const char *dir, const char *prefix)
{
    DIR *d = opendir(dir);
    assert_non_null(d);
    int n = 0;
    for (struct dirent *e; (e = readdir(d));)
        n += strncmp(e->d_name, prefix, strlen(prefix)) == 0;
    closedir(d);
    return n;
}

static char *slurp(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    static char buf[4][1 << 20];
    static int k = 0;
    k = (k + 1) % 4;
    const size_t n = fread(buf[k], 1, sizeof buf[k] - 1, f);
    buf[k][n] = '\0';
    fclose(f);
    return buf[k];
}

/* A write that fails half-way (a file-size limit, which binds root too) leaves the previous file
 * as it was and no temporary beside it; a successful rerun replaces it. */
static void failed_writes_leave_the_previous_files(void **state)
{
    (void)state;
    static run_result r;
    char line[1024];
    const char *csv = tmp("kept.csv");
    FILE *f = fopen(csv, "w");
    assert_non_null(f);
    fputs("previous\n", f);
    fclose(f);
    snprintf(line, sizeof line, "ulimit -f 64; '%s' simulate --distance 50 --csv '%s'", VDS_BINARY, csv);
    run_line(line, &r);
    assert_int_equal(r.code, 4);
    assert_message(&r, "simulate", "kept.csv: cannot write: File too large");
    assert_string_equal(slurp(csv), "previous\n");
    assert_int_equal(count_prefixed(tmp_dir, ".kept.csv."), 0);
    snprintf(line, sizeof line, "ulimit -f 64; '%s' sweep --case I --points 100000 --csv '%s'", VDS_BINARY, csv);
    run_line(line, &r);
    assert_int_equal(r.code, 4);
    assert_string_equal(slurp(csv), "previous\n");
    assert_int_equal(count_prefixed(tmp_dir, ".kept.csv."), 0);
    run_line(line + strlen("ulimit -f 64; "), &r); /* without the limit it is replaced */
    assert_int_equal(r.code, 0);
    assert_non_null(strstr(slurp(csv), "p,u1,u2,status"));

    /* the report folder: a rerun that fails keeps every file of the previous run */
    char dir[256];
    snprintf(dir, sizeof dir, "%s", tmp("kept-report"));
    runf(&r, "report --out %s --distance 5 --runs 2 --no-figures --quiet --drive-distance 5", dir);
    assert_int_equal(r.code, 0);
    static char md[1 << 18], sweep[1 << 18];
    char path[512];
    snprintf(path, sizeof path, "%s/report.md", dir);
    snprintf(md, sizeof md, "%s", slurp(path));
    snprintf(path, sizeof path, "%s/sweep-case-III.csv", dir);
    snprintf(sweep, sizeof sweep, "%s", slurp(path));
    assert_true(strlen(md) < sizeof md - 1 && strlen(sweep) < sizeof sweep - 1);
    snprintf(line, sizeof line, "ulimit -f 16; '%s' report --out '%s' --distance 8 --runs 3 "
                                "--points 2001 --no-figures --quiet --drive-distance 5", VDS_BINARY, dir);
    run_line(line, &r);
    assert_int_equal(r.code, 4);
    assert_message(&r, "report", "cannot write: File too large");
    snprintf(path, sizeof path, "%s/report.md", dir);
    assert_string_equal(slurp(path), md);
    snprintf(path, sizeof path, "%s/sweep-case-III.csv", dir);
    assert_string_equal(slurp(path), sweep);
    assert_int_equal(count_prefixed(dir, "."), 2); /* only . and .. */
    remove_tree(dir);
}

/* The report's time-domain part: a table per place and mode with every driveline, its numbers
 * the objects vds drive --json prints for the same run and what the mode holds equal, figures
 * drawn from their own data files; --no-drive skips it. */
static void report_time_domain_is_vds_drive(void **state)
{
    (void)state;
    static run_result r, s;
    char dir[256], path[512];
    snprintf(dir, sizeof dir, "%s", tmp("report-td"));
    runf(&r, "report --out %s --distance 5 --runs 1 --points 21 --drive-distance 15 "
             "--drive-speed 3 --drive-power 45000 --drive-circle 20 --quiet", dir);
    if (r.code != 0)
        fail_msg("vds report exited %d: %s", r.code, r.err);
    snprintf(path, sizeof path, "%s/report.json", dir);
    cJSON *rep = read_json_file(path);
    assert_non_null(rep);
    const cJSON *td = cJSON_GetObjectItem(rep, "time_domain");
    assert_true(cJSON_IsTrue(cJSON_GetObjectItem(td, "available")));
    assert_close(num(td, "distance_m"), 15, 0);
    assert_close(num(td, "speed_m_s"), 3, 0);
    assert_close(num(td, "power_W"), 45000, 0);
    assert_close(num(td, "circle_radius_m"), 20, 0);
    const cJSON *places = cJSON_GetObjectItem(td, "places");
    assert_int_equal(cJSON_GetArraySize(places), 2); /* no --terrain: nsl only */
    snprintf(path, sizeof path, "%s/report.md", dir);
    static char md[1 << 20];
    snprintf(md, sizeof md, "%s", slurp(path));
    static const char *const place[2][2] = {{"nsl-straight", "straight"}, {"nsl-circle", "circle:20"}};
    static const char *const mode[3][2] = {{"fixed-omega0", "--mode fixed-omega0"},
                                           {"speed", "--mode speed --speed 3"},
                                           {"power", "--mode power:45000"}};
    for (int p = 0; p < 2; ++p)
        for (int m = 0; m < 3; ++m) {
            char args[256];
            snprintf(args, sizeof args, "drive --preset paper-4x4 --course %s --distance 15 "
                                        "--no-steady --json %s", place[p][1], mode[m][1]);
            run(args, &s);
            assert_int_equal(s.code, 0);
            cJSON *drive = cJSON_Parse(s.out);
            assert_non_null(drive);
            const cJSON *in_report = cJSON_GetObjectItem(
                cJSON_GetObjectItem(cJSON_GetObjectItem(places, place[p][0]), "modes"), mode[m][0]);
            assert_non_null(in_report);
            assert_string_equal(cJSON_GetObjectItem(in_report, "holds_equal")->valuestring,
                                cJSON_GetObjectItem(cJSON_GetObjectItem(drive, "mode"), "holds_equal")->valuestring);
            const cJSON *want = cJSON_GetObjectItem(drive, "drivelines");
            const cJSON *got = cJSON_GetObjectItem(in_report, "drivelines");
            assert_int_equal(cJSON_GetArraySize(want), 8);
            assert_int_equal(cJSON_GetArraySize(got), 8);
            /* the table of this place and mode, every driveline a row with its V_mean */
            char title[128];
            snprintf(title, sizeof title, "**Terrain nsl, %s: mode %s**", place[p][1], mode[m][0]);
            const char *at = strstr(md, title);
            if (!at)
                fail_msg("report.md lacks the table %s", title);
            const char *end = strstr(at + strlen(title), "\n**");
            for (const cJSON *e = want->child; e; e = e->next) {
                if (!cJSON_Compare(e, cJSON_GetObjectItem(got, e->string), 1))
                    fail_msg("%s %s %s: the report's object differs from vds drive's", place[p][0],
                             mode[m][0], e->string);
                char row[160];
                snprintf(row, sizeof row, "\n| %s | yes | %.4f |", e->string, num(e, "V_mean_m_s"));
                const char *hit = strstr(at, row);
                if (!hit || (end && hit > end))
                    fail_msg("the table %s lacks the row %s", title, row + 1);
            }
            cJSON_Delete(drive);
        }
    const cJSON *sum = cJSON_GetObjectItem(rep, "summary");
    int said = 0;
    for (int k = 0; k < cJSON_GetArraySize(sum); ++k)
        said += strstr(cJSON_GetArrayItem(sum, k)->valuestring, "Time domain (vds drive, 15 m") != NULL;
    assert_int_equal(said, 1);
    cJSON_Delete(rep);
    assert_non_null(strstr(md, "**Terrain nsl, circle:20: the vds driveline's estimator**"));
    static const char *const figs[] = {"drive_nsl_straight_speed", "drive_nsl_straight_slip",
                                       "drive_nsl_straight_torque", "drive_nsl_circle_speed",
                                       "drive_nsl_circle_slip", "drive_nsl_circle_torque",
                                       "drive_nsl_circle_path"};
    for (size_t k = 0; k < sizeof figs / sizeof figs[0]; ++k)
        for (int e = 0; e < 3; ++e) {
            static const char *const ext[] = {".gp", ".png", ".svg"};
            char name[128];
            snprintf(name, sizeof name, "%s%s", figs[k], ext[e]);
            if (!file_exists(dir, name))
                fail_msg("missing %s", name);
        }
    assert_false(file_exists(dir, "drive_nsl_straight_path.gp")); /* a path on the circle only */
    assert_true(file_exists(dir, "drive-nsl-circle-vds.csv"));
    assert_true(file_exists(dir, "drive-nsl-straight-tcs.csv"));
    assert_false(file_exists(dir, "drive-nsl-circle-open.csv")); /* not a figure driveline */
    snprintf(path, sizeof path, "%s/drive-drivelines.csv", dir);
    size_t lines = 0;
    for (const char *c = slurp(path); *c; ++c)
        lines += *c == '\n';
    assert_int_equal(lines, 1 + 2 * 3 * 8);
    remove_tree(dir);
    runf(&r, "report --out %s --distance 5 --runs 1 --points 21 --no-figures --quiet --no-drive", dir);
    assert_int_equal(r.code, 0);
    snprintf(path, sizeof path, "%s/report.md", dir);
    assert_non_null(strstr(slurp(path), "## The time-domain vehicle: every driveline in time (vds "
                                        "drive)\n\nNot run (--no-drive).\n"));
    assert_false(file_exists(dir, "drive-drivelines.csv"));
    assert_false(file_exists(dir, "drive_nsl_straight_speed.gp"));
    snprintf(path, sizeof path, "%s/report.json", dir);
    rep = read_json_file(path);
    td = cJSON_GetObjectItem(rep, "time_domain");
    assert_true(cJSON_IsFalse(cJSON_GetObjectItem(td, "enabled")));
    assert_true(cJSON_IsFalse(cJSON_GetObjectItem(td, "available")));
    cJSON_Delete(rep);
    remove_tree(dir);
}

/* The injection payload of issue 10 as a terrain name through vds report with gnuplot: the
 * reader may refuse the name (exit 2); if it accepts it, the report is drawn and nothing runs. */
static void report_runs_no_code_from_a_terrain_name(void **state)
{
    (void)state;
    static run_result r;
    char dir[256], terrain[256], pwned[300];
    snprintf(dir, sizeof dir, "%s", tmp("hostile"));
    snprintf(terrain, sizeof terrain, "%s", tmp("hostile.json"));
    FILE *f = fopen(terrain, "w");
    assert_non_null(f);
    fputs("{\"name\": \"x\\\"\\nsystem(\\\"touch PWNED\\\")\\nset title \\\"\",\n"
          " \"mu_px\": {\"process\": \"gauss-markov\", \"mean\": 0.5, \"std\": 0.1,"
          " \"correlation_length_m\": 1.0, \"min\": 0.05, \"max\": 1.0},\n"
          " \"radius_factor\": {\"process\": \"gauss-markov\", \"mean\": 1.0, \"std\": 0.01,"
          " \"correlation_length_m\": 1.0, \"min\": 0.9, \"max\": 1.1}}\n", f);
    fclose(f);
    runf(&r, "report --terrain %s --out %s --distance 5 --runs 2 --quiet --drive-distance 5", terrain, dir);
    if (r.code != 0 && r.code != 2)
        fail_msg("vds report exited %d: %s", r.code, r.err);
    snprintf(pwned, sizeof pwned, "%s/PWNED", dir);
    struct stat st;
    assert_true(stat(pwned, &st) != 0);
    if (r.code == 0) {
        char path[300];
        snprintf(path, sizeof path, "%s/fig08_peak_friction_1s.png", dir);
        assert_int_equal(stat(path, &st), 0); /* gnuplot did run the script */
        snprintf(path, sizeof path, "%s/drive_terrain_circle_path.png", dir);
        assert_int_equal(stat(path, &st), 0); /* and the time-domain ones on that terrain */
        snprintf(path, sizeof path, "%s/report.html", dir);
        /* the name is text in the HTML: its quotes escaped, its newlines spaces */
        assert_non_null(strstr(slurp(path), "terrain x&quot; system(&quot;touch PWNED&quot;) set title &quot;,"));
    }
    remove_tree(dir);
    remove(terrain);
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
        cmocka_unit_test(stdout_errors_give_exit_4),
        cmocka_unit_test(option_errors_name_the_option_and_what_is_allowed),
        cmocka_unit_test(help_lists_every_option_and_exit_code),
        cmocka_unit_test(simulate_says_when_a_driveline_cannot_move),
        cmocka_unit_test(text_outputs_have_no_negative_zero),
        cmocka_unit_test(failed_writes_leave_the_previous_files),
        cmocka_unit_test(report_runs_no_code_from_a_terrain_name),
        cmocka_unit_test(report_time_domain_is_vds_drive),
        cmocka_unit_test(eval_overrides_match_the_library),
        cmocka_unit_test(eval_drivelines_and_motor_limits),
        cmocka_unit_test(sweep_axle_groups_on_6x6_and_8x8),
        cmocka_unit_test(warnings_on_stderr_and_in_json),
        cmocka_unit_test(your_vehicle_your_report),
        cmocka_unit_test(the_paper_report_says_what_is_reproduced),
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
