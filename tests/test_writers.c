/* The writers of the vds program on their own: the escapers against hostile names, CSV headers
 * that stay valid RFC 4180, gnuplot scripts that run no code from a name (gnuplot is run on
 * them), atomic files that leave the previous file intact, numbers without "-0" or "nan". */
#define _XOPEN_SOURCE 700
#include "test_util.h"

#include <dirent.h>
#include <errno.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include <gsl/gsl_errno.h>

#include "cli_common.h"
#include "cli_out.h"
#include "escape.h"
#include "outputs.h"
#include "outputs_drive.h"
#include "report_drive_figures.h"
#include "report_figures.h"
#include "vds/study.h"

/* The payload of the injection reports: it closes a double-quoted gnuplot string, runs a shell
 * command on a line of its own and reopens a string. */
static const char payload[] = "x\"\nsystem(\"touch PWNED\")\nset title \"";

static char tmp_dir[64];

static const char *tmp(const char *name)
{
    static char ring[8][512];
    static int k = 0;
    k = (k + 1) % 8;
    snprintf(ring[k], sizeof ring[k], "%s/%s", tmp_dir, name);
    return ring[k];
}

static char *read_all(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return NULL;
    fseek(f, 0, SEEK_END);
    const long n = ftell(f);
    fseek(f, 0, SEEK_SET);
    char *buf = malloc((size_t)n + 1);
    assert_non_null(buf);
    const size_t got = fread(buf, 1, (size_t)n, f);
    buf[got] = '\0';
    fclose(f);
    return buf;
}

static void write_all(const char *path, const char *text)
{
    FILE *f = fopen(path, "wb");
    assert_non_null(f);
    fputs(text, f);
    assert_int_equal(fclose(f), 0);
}

static int exists(const char *path)
{
    struct stat st;
    return stat(path, &st) == 0;
}

/* Number of entries of dir whose name starts with prefix. */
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

/* ---- escapers ---------------------------------------------------------------------------------- */

static void csv_fields_follow_rfc4180(void **state)
{
    (void)state;
    char buf[256];
    assert_int_equal(esc_csv(buf, sizeof buf, "FL"), 2);
    assert_string_equal(buf, "FL");
    esc_csv(buf, sizeof buf, "a,b");
    assert_string_equal(buf, "\"a,b\"");
    esc_csv(buf, sizeof buf, "say \"hi\"");
    assert_string_equal(buf, "\"say \"\"hi\"\"\"");
    esc_csv(buf, sizeof buf, "two\nlines\r");
    assert_string_equal(buf, "\"two\nlines\r\"");
    esc_csv(buf, sizeof buf, payload);
    assert_string_equal(buf, "\"x\"\"\nsystem(\"\"touch PWNED\"\")\nset title \"\"\"");
    /* the needed length is returned when it does not fit, and the result stays terminated */
    char small[4];
    assert_int_equal(esc_csv(small, sizeof small, "a,b"), 5);
    assert_true(strlen(small) < sizeof small);
}

static void html_escapes_markup_and_quotes(void **state)
{
    (void)state;
    char buf[256];
    esc_html(buf, sizeof buf, "<script>alert('x')</script> & \"q\"");
    assert_string_equal(buf, "&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt; &amp; &quot;q&quot;");
    esc_html(buf, sizeof buf, "a\nb\x01" "c\td");
    assert_string_equal(buf, "a b c\td");
    /* truncation never cuts an entity */
    char small[6];
    esc_html(small, sizeof small, "ab&cd");
    assert_string_equal(small, "ab");
}

static void markdown_cells_stay_cells(void **state)
{
    (void)state;
    char buf[256];
    esc_markdown(buf, sizeof buf, "a|b\\c`d");
    assert_string_equal(buf, "a\\|b\\\\c\\`d");
    esc_markdown(buf, sizeof buf, "<img src=x onerror=alert(1)> & ok");
    assert_string_equal(buf, "&lt;img src=x onerror=alert(1)&gt; &amp; ok");
    esc_markdown(buf, sizeof buf, "[click](javascript:alert(1))");
    assert_string_equal(buf, "[click]\\(javascript:alert(1))");
    esc_markdown(buf, sizeof buf, "line1\n| x | y |\r\n# heading");
    assert_null(strchr(buf, '\n'));
    assert_null(strchr(buf, '\r'));
    assert_string_equal(buf, "line1 \\| x \\| y \\|  # heading");
    /* the program's labels are unchanged */
    esc_markdown(buf, sizeof buf, "eta_vmp^max [%]");
    assert_string_equal(buf, "eta_vmp^max [%]");
}

static void gnuplot_strings_are_single_quoted(void **state)
{
    (void)state;
    char buf[256];
    esc_gnuplot(buf, sizeof buf, "FL");
    assert_string_equal(buf, "'FL'");
    esc_gnuplot(buf, sizeof buf, "it's");
    assert_string_equal(buf, "'it''s'");
    esc_gnuplot(buf, sizeof buf, payload);
    assert_string_equal(buf, "'x\" system(\"touch PWNED\") set title \"'");
    esc_gnuplot(buf, sizeof buf, "`touch X` @m \\n");
    assert_string_equal(buf, "'`touch X` @m \\n'"); /* literal inside single quotes */
    /* a quote count that is always even inside the literal: no way out of it */
    const char *hostile = "'''\n'\x7f";
    esc_gnuplot(buf, sizeof buf, hostile);
    assert_string_equal(buf, "''''''' '' '");
}

static void terminal_text_has_no_control_characters(void **state)
{
    (void)state;
    assert_string_equal(cli_text("FL").s, "FL");
    assert_string_equal(cli_text("a\x1b[2Jb\nc\rd\x7f").s, "a?[2Jb?c?d?");
    char longname[300];
    memset(longname, 'n', sizeof longname - 1);
    longname[sizeof longname - 1] = '\0';
    assert_int_equal(strlen(cli_text(longname).s), 127);
}

static void numbers_never_show_minus_zero_or_nan(void **state)
{
    (void)state;
    assert_string_equal(cli_fixed(-0.0, 3).s, "0.000");
    assert_string_equal(cli_fixed(-0.0004, 3).s, "0.000");
    assert_string_equal(cli_fixed(-0.0006, 3).s, "-0.001");
    assert_string_equal(cli_fixed(NAN, 3).s, "n/a");
    assert_string_equal(cli_fixed(HUGE_VAL, 3).s, "n/a");
    assert_string_equal(cli_fixed(1e300, 2).s, "1.00e+300");
    assert_string_equal(cli_signed(-0.001, 2).s, "+0.00");
    assert_string_equal(cli_signed(0.5, 2).s, "+0.50");
    assert_string_equal(cli_signed(-0.5, 2).s, "-0.50");
    assert_string_equal(cli_general(-0.0, 6).s, "0");
    assert_string_equal(cli_general(1000.0, 6).s, "1000");
}

/* ---- CSV headers with hostile wheel names ------------------------------------------------------ */

/* Splits one RFC 4180 record at *p into fields[], advancing *p past its line end. */
static size_t csv_record(const char **p, char fields[][160], size_t max)
{
    size_t n = 0, len = 0;
    int quoted = 0;
    const char *s = *p;
    fields[0][0] = '\0';
    for (;; ++s) {
        const char c = *s;
        if (quoted) {
            if (c == '\0')
                fail_msg("unterminated quoted field");
            if (c == '"' && s[1] == '"') {
                fields[n][len++] = '"';
                ++s;
            } else if (c == '"') {
                quoted = 0;
            } else {
                fields[n][len++] = c;
            }
        } else if (c == '"' && len == 0) {
            quoted = 1;
        } else if (c == ',' || c == '\n' || c == '\0') {
            fields[n][len] = '\0';
            ++n;
            if (c != ',') {
                *p = c ? s + 1 : s;
                return n;
            }
            assert_true(n < max);
            len = 0;
        } else {
            assert_true(c != '"'); /* a bare quote inside an unquoted field is not RFC 4180 */
            fields[n][len++] = c;
        }
        assert_true(len < 159);
    }
}

static vds_vehicle_spec hostile_vehicle(void)
{
    vds_vehicle_spec veh;
    assert_int_equal(vds_vehicle_preset("paper-4x4", &veh), VDS_OK);
    static const char *const names[4] = {"a,b", "say \"hi\"", "two\nlines", payload};
    for (size_t i = 0; i < 4; ++i)
        snprintf(veh.info[i].name, sizeof veh.info[i].name, "%s", names[i]);
    snprintf(veh.name, sizeof veh.name, "%s", payload);
    return veh;
}

static void series_csv_header_survives_hostile_wheel_names(void **state)
{
    (void)state;
    const vds_vehicle_spec veh = hostile_vehicle();
    vds_terrain_spec ter;
    assert_int_equal(vds_terrain_preset("nsl", &ter), 0);
    vds_sim_config cfg = vds_sim_config_default();
    cfg.distance_m = 1.0;
    cfg.keep_series = 1;
    vds_sim_result r;
    assert_int_equal(vds_simulate(&veh, &ter, &cfg, &r), 0);
    assert_int_equal(out_series_csv("test", tmp("series.csv"), &veh, &r, 0, r.n_points, 1), 0);
    char *text = read_all(tmp("series.csv"));
    assert_non_null(text);
    static char head[256][160], row[256][160];
    const char *p = text;
    const size_t nh = csv_record(&p, head, 256);
    const size_t nr = csv_record(&p, row, 256);
    assert_int_equal(nh, nr); /* the header has exactly one name per data column */
    size_t nd = 0; /* the drivelines with a series */
    for (int d = 0; d < VDS_N_DRIVELINES; ++d)
        nd += r.eta[d] != NULL;
    assert_true(nd >= 3);
    assert_int_equal(nh, 1 + 2 * 4 + nd * (4 + 5 * 4));
    assert_string_equal(head[0], "x_m");
    for (size_t i = 0; i < 4; ++i) {
        char want[160];
        snprintf(want, sizeof want, "mu_%s", veh.info[i].name);
        assert_string_equal(head[out_series_column(&r, OUT_COL_MU, -1, i) - 1], want);
        snprintf(want, sizeof want, "r_m_%s", veh.info[i].name);
        assert_string_equal(head[out_series_column(&r, OUT_COL_R, -1, i) - 1], want);
        snprintf(want, sizeof want, "vds_F_N_%s", veh.info[i].name);
        assert_string_equal(head[out_series_column(&r, OUT_COL_F, VDS_DRIVELINE_VDS, i) - 1], want);
        snprintf(want, sizeof want, "locked_omega_rad_s_%s", veh.info[i].name);
        assert_string_equal(head[out_series_column(&r, OUT_COL_OMEGA, VDS_DRIVELINE_LOCKED, i) - 1],
                            want);
    }
    assert_string_equal(head[out_series_column(&r, OUT_COL_STATUS, VDS_DRIVELINE_OPEN, 0) - 1],
                        "open_status");
    assert_string_equal(head[out_series_column(&r, OUT_COL_S_DA, VDS_DRIVELINE_VDS, 0) - 1],
                        "vds_s_da");
    assert_string_equal(row[out_series_column(&r, OUT_COL_STATUS, VDS_DRIVELINE_VDS, 0) - 1], "ok");
    assert_null(strstr(text, "nan"));
    free(text);
    vds_sim_result_free(&r);
}

/* The whole-course envelope: every bin's min, max and mean are those of every step of the bin
 * (over the driveline's mobile steps), under column names that the column function gives. */
static void envelope_is_every_step_of_each_bin(void **state)
{
    (void)state;
    const vds_vehicle_spec veh = hostile_vehicle();
    vds_terrain_spec ter;
    assert_int_equal(vds_terrain_preset("nsl", &ter), 0);
    vds_sim_config cfg = vds_sim_config_default();
    cfg.distance_m = 3.0;
    cfg.keep_series = 1;
    vds_sim_result r;
    assert_int_equal(vds_simulate(&veh, &ter, &cfg, &r), 0);
    const size_t bins = 7, n = r.n_points;
    assert_int_equal(out_envelope_csv("test", tmp("env.csv"), &veh, &r, bins), 0);
    char *text = read_all(tmp("env.csv"));
    assert_non_null(text);
    static char head[1024][160], row[1024][160];
    const char *p = text;
    const size_t nh = csv_record(&p, head, 1024);
    assert_string_equal(head[0], "x_m");
    char want[160];
    snprintf(want, sizeof want, "mu_%s_max", veh.info[2].name);
    assert_string_equal(head[out_envelope_column(&r, OUT_COL_MU, -1, 2, OUT_MAX) - 1], want);
    snprintf(want, sizeof want, "vds_F_N_%s_mean", veh.info[1].name);
    assert_string_equal(head[out_envelope_column(&r, OUT_COL_F, VDS_DRIVELINE_VDS, 1, OUT_MEAN) - 1],
                        want);
    assert_string_equal(head[out_envelope_column(&r, OUT_COL_ETA, VDS_DRIVELINE_OPEN, 0, OUT_MIN) - 1],
                        "open_eta_min");
    assert_string_equal(head[out_envelope_column(&r, OUT_COL_STATUS, VDS_DRIVELINE_LOCKED, 0, OUT_MIN) - 1],
                        "locked_mobile_fraction");
    for (size_t b = 0; b < bins; ++b) {
        assert_int_equal(csv_record(&p, row, 1024), nh);
        const size_t j0 = b * n / bins, j1 = (b + 1) * n / bins;
        assert_close(atof(row[0]), (double)j0 * cfg.dx_m, 1e-9);
        assert_close(atof(row[1]), (double)(j1 - 1) * cfg.dx_m, 1e-9);
        for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
            if (!r.eta[d])
                continue;
            double lo = HUGE_VAL, hi = -HUGE_VAL, sum = 0.0, F_lo = HUGE_VAL;
            size_t m = 0;
            for (size_t j = j0; j < j1; ++j)
                if (r.status[d][j] == 0) {
                    lo = fmin(lo, r.eta[d][j]);
                    hi = fmax(hi, r.eta[d][j]);
                    sum += r.eta[d][j];
                    F_lo = fmin(F_lo, r.F[d][3 * n + j]);
                    ++m;
                }
            const double tol = 1e-7; /* 8 significant digits in the file */
            assert_close(atof(row[out_envelope_column(&r, OUT_COL_ETA, d, 0, OUT_MIN) - 1]), lo, tol);
            assert_close(atof(row[out_envelope_column(&r, OUT_COL_ETA, d, 0, OUT_MAX) - 1]), hi, tol);
            assert_close(atof(row[out_envelope_column(&r, OUT_COL_ETA, d, 0, OUT_MEAN) - 1]),
                         sum / (double)m, tol);
            assert_close(atof(row[out_envelope_column(&r, OUT_COL_F, d, 3, OUT_MIN) - 1]), F_lo,
                         1e-7 * fabs(F_lo));
            assert_close(atof(row[out_envelope_column(&r, OUT_COL_STATUS, d, 0, OUT_MIN) - 1]),
                         (double)m / (double)(j1 - j0), 1e-12);
        }
        double mu_hi = -HUGE_VAL;
        for (size_t j = j0; j < j1; ++j)
            mu_hi = fmax(mu_hi, r.terrain.mu_px[2 * n + j]);
        assert_close(atof(row[out_envelope_column(&r, OUT_COL_MU, -1, 2, OUT_MAX) - 1]), mu_hi, 1e-7);
    }
    assert_int_equal(*p, '\0'); /* bins rows, no more */
    assert_int_equal(out_envelope_column(&r, OUT_COL_T, VDS_DRIVELINE_OPEN, 0, OUT_MIN), 0);
    free(text);
    vds_sim_result_free(&r);
}

/* ---- gnuplot: nothing in a name runs ----------------------------------------------------------- */

static int have_gnuplot(void) { return system("command -v gnuplot >/dev/null 2>&1") == 0; }

/* The three sweeps into sw[3] (the caller frees them) and their CSV files into dir. */
static void write_sweeps(const vds_vehicle_spec *veh, const char *dir, vds_study_sweep *sw)
{
    for (int k = 1; k <= 3; ++k) {
        assert_int_equal(vds_study_sweep_run(veh, (vds_sweep_case)k, 21, 1e-8, &sw[k - 1]), VDS_OK);
        char name[64], path[512];
        snprintf(name, sizeof name, "sweep-case-%s.csv", out_case_name((vds_sweep_case)k));
        snprintf(path, sizeof path, "%s/%s", dir, name);
        assert_int_equal(out_sweep_csv("test", path, &sw[k - 1]), 0);
    }
}

static void gnuplot_runs_no_code_from_names(void **state)
{
    (void)state;
    if (!have_gnuplot()) {
        print_message("SKIPPED: gnuplot is not installed (scripts/deps.sh installs gnuplot-nox)\n");
        skip();
    }
    char dir[128];
    snprintf(dir, sizeof dir, "%s/gp_XXXXXX", tmp_dir);
    assert_non_null(mkdtemp(dir));
    vds_vehicle_spec veh = hostile_vehicle();
    snprintf(veh.info[1].name, sizeof veh.info[1].name, "</text><script>x()</script>");
    vds_terrain_spec ter;
    assert_int_equal(vds_terrain_preset("nsl", &ter), 0);
    snprintf(ter.name, sizeof ter.name, "%s", payload);
    vds_sim_config cfg = vds_sim_config_default();
    cfg.distance_m = 2.0;
    cfg.keep_series = 1;
    vds_sim_result r;
    assert_int_equal(vds_simulate(&veh, &ter, &cfg, &r), 0);
    char path[512];
    snprintf(path, sizeof path, "%s/course-1s.csv", dir);
    assert_int_equal(out_series_csv("test", path, &veh, &r, 0, r.n_points, 1), 0);
    snprintf(path, sizeof path, "%s/course-envelope.csv", dir);
    assert_int_equal(out_envelope_csv("test", path, &veh, &r, 20), 0);
    vds_study_sweep sweeps[3];
    write_sweeps(&veh, dir, sweeps);
    report_fig_ctx fc;
    memset(&fc, 0, sizeof fc);
    fc.vehicle = veh.name;
    fc.n_wheels = 4;
    for (size_t i = 0; i < 4; ++i)
        fc.wheel_names[i] = veh.info[i].name;
    fc.terrain = ter.name;
    fc.norm = "ratio-sum";
    fc.seed = 1;
    fc.course = &r;
    fc.window_m = 1.0;
    fc.sweeps = sweeps;
    for (size_t i = 0; i < 4; ++i)
        fc.r0_m[i] = veh.model.wheel[i].r0_m;
    fc.eta_max = sweeps[2].optimum.eta_vmp;
    fc.u1_opt = sweeps[2].optimum.u1;
    fc.s_dv_min = sweeps[2].optimum.s_dv;
    fc.eta_I_from = fc.eta_II_from = 0.6;
    fc.eta_I_to = fc.eta_II_to = 1.0;
    assert_int_equal(report_write_figure_scripts("test", dir, &fc), 0);
    for (size_t k = 0; k < report_figure_count(); ++k) {
        char name[128], title[160];
        assert_int_equal(report_figure_info(k, name, sizeof name, title, sizeof title), 0);
        const int rc = report_run_gnuplot(dir, name);
        if (rc != 0)
            fail_msg("gnuplot failed (%d) on %s/%s.gp", rc, dir, name);
        snprintf(path, sizeof path, "%s/%s.png", dir, name);
        assert_true(exists(path)); /* it did draw: the script ran to the end */
    }
    snprintf(path, sizeof path, "%s/PWNED", dir);
    assert_false(exists(path));
    assert_int_equal(count_prefixed(dir, ".fig"), 0); /* no temporary pictures left */
    /* gnuplot's SVG carries the names as text, not markup (report.html inlines it) */
    snprintf(path, sizeof path, "%s/fig10_open_forces_slippage_1s.svg", dir);
    char *svg = read_all(path);
    assert_non_null(svg);
    assert_null(strstr(svg, "<script"));
    free(svg);
    /* the control: the same payload in a naive script does run, so the test can fail */
    snprintf(path, sizeof path, "%s/naive.gp", dir);
    char naive[512];
    snprintf(naive, sizeof naive, "set terminal dumb\nset output '/dev/null'\nset title \"%s\"\n", payload);
    write_all(path, naive);
    char cmd[700];
    snprintf(cmd, sizeof cmd, "cd '%s' && gnuplot naive.gp >/dev/null 2>&1", dir);
    (void)system(cmd);
    snprintf(path, sizeof path, "%s/PWNED", dir);
    assert_true(exists(path));
    vds_sim_result_free(&r);
    for (int k = 0; k < 3; ++k)
        vds_study_sweep_free(&sweeps[k]);
}

/* The time-domain figures (report_drive_figures.c) with hostile vehicle, wheel and terrain
 * names: the scripts and their data are written (one per figure, every series column found by
 * its exact name), and, where gnuplot exists, drawn without running anything. */
static void drive_figures_run_no_code_from_names(void **state)
{
    (void)state;
    char dir[128];
    snprintf(dir, sizeof dir, "%s/gpd_XXXXXX", tmp_dir);
    assert_non_null(mkdtemp(dir));
    vds_vehicle_spec veh = hostile_vehicle();
    /* the first wheel's name is in the slip figure's title: a backquoted command and a quote */
    snprintf(veh.info[0].name, sizeof veh.info[0].name, "`touch PWNED`'\n@x");
    vds_terrain_spec ter;
    assert_int_equal(vds_terrain_preset("nsl", &ter), 0);
    snprintf(ter.name, sizeof ter.name, "%s", payload);
    vds_study_drive_config c = vds_study_drive_config_default();
    c.distance_m = 3.0;
    c.own_terrain = 1;
    c.threads = 1;
    vds_study_drive d;
    char err[VDS_ERRMSG_LEN];
    assert_int_equal(vds_study_drive_run(&veh, &ter, &c, &d, err), VDS_OK);
    assert_true(d.available);
    assert_int_equal(report_write_drive_data("test", dir, &d), 0);
    assert_int_equal(report_write_drive_figure_scripts("test", dir, &d), 0);
    assert_int_equal(report_drive_figure_count(&d), 3 + 4 + 3 + 4); /* paths on the circles */
    char path[512];
    for (size_t k = 0; k < report_drive_figure_count(&d); ++k) {
        char name[128], title[200];
        assert_int_equal(report_drive_figure_info(&d, k, name, sizeof name, title, sizeof title), 0);
        snprintf(path, sizeof path, "%s/%s.gp", dir, name);
        char *gp = read_all(path);
        assert_non_null(gp);
        assert_null(strstr(gp, "\nsystem(")); /* the payload's line break did not get through */
        assert_null(strstr(gp, "\n@x"));
        free(gp);
    }
    assert_int_equal(report_drive_figure_info(&d, report_drive_figure_count(&d), path, 8, path, 8), -1);
    /* the series file's header: the columns the scripts address hold what they say */
    snprintf(path, sizeof path, "%s/drive-terrain-circle-vds.csv", dir);
    char *text = read_all(path);
    assert_non_null(text);
    static char head[256][160], row[256][160];
    const char *p = text;
    const size_t nh = csv_record(&p, head, 256), nr = csv_record(&p, row, 256);
    assert_int_equal(nh, nr);
    assert_int_equal(nh, 2 + vds_drive_series_columns(4));
    assert_string_equal(head[0], "driveline");
    assert_string_equal(row[0], "vds");
    assert_string_equal(head[out_drive_series_column(&d.vehicle, -1, "s_m") - 1], "s_m");
    for (size_t i = 0; i < 4; ++i) {
        char want[160];
        snprintf(want, sizeof want, "%s_T_N_m", veh.info[i].name);
        assert_string_equal(head[out_drive_series_column(&d.vehicle, (int)i, "T_N_m") - 1], want);
    }
    assert_int_equal(out_drive_series_column(&d.vehicle, 4, "T_N_m"), 0);
    assert_int_equal(out_drive_series_column(&d.vehicle, -1, "no_such_column"), 0);
    free(text);
    if (!have_gnuplot()) {
        vds_study_drive_free(&d);
        print_message("SKIPPED: gnuplot is not installed (scripts/deps.sh installs gnuplot-nox)\n");
        skip();
    }
    for (size_t k = 0; k < report_drive_figure_count(&d); ++k) {
        char name[128], title[200];
        assert_int_equal(report_drive_figure_info(&d, k, name, sizeof name, title, sizeof title), 0);
        const int rc = report_run_gnuplot(dir, name);
        if (rc != 0)
            fail_msg("gnuplot failed (%d) on %s/%s.gp", rc, dir, name);
        snprintf(path, sizeof path, "%s/%s.png", dir, name);
        assert_true(exists(path));
    }
    snprintf(path, sizeof path, "%s/PWNED", dir);
    assert_false(exists(path));
    vds_study_drive_free(&d);
    /* the control: a backquote in a naive double-quoted title does run */
    snprintf(path, sizeof path, "%s/naive.gp", dir);
    write_all(path, "set terminal dumb\nset output '/dev/null'\nset title \"`touch PWNED`\"\n");
    char cmd[700];
    snprintf(cmd, sizeof cmd, "cd '%s' && gnuplot naive.gp >/dev/null 2>&1", dir);
    (void)system(cmd);
    snprintf(path, sizeof path, "%s/PWNED", dir);
    assert_true(exists(path));
}

/* ---- atomic files ------------------------------------------------------------------------------ */

static void atomic_file_replaces_the_previous_one_whole(void **state)
{
    (void)state;
    const char *target = tmp("atomic.txt");
    write_all(target, "previous\n");
    assert_int_equal(chmod(target, 0640), 0);
    cli_out o;
    assert_int_equal(cli_out_open(&o, "test", target), 0);
    cli_out_puts(&o, "new\n");
    /* until the close, the previous file is what readers see */
    char *mid = read_all(target);
    assert_string_equal(mid, "previous\n");
    free(mid);
    assert_int_equal(cli_out_close(&o), VDS_EXIT_OK);
    char *now = read_all(target);
    assert_string_equal(now, "new\n");
    free(now);
    struct stat st;
    assert_int_equal(stat(target, &st), 0);
    assert_int_equal(st.st_mode & 0777, 0640); /* its mode kept */
    assert_int_equal(count_prefixed(tmp_dir, ".atomic.txt."), 0);
    /* abandoned: the previous file stays */
    assert_int_equal(cli_out_open(&o, "test", target), 0);
    cli_out_puts(&o, "never\n");
    cli_out_discard(&o);
    now = read_all(target);
    assert_string_equal(now, "new\n");
    free(now);
    assert_int_equal(count_prefixed(tmp_dir, ".atomic.txt."), 0);
}

/* A write that fails half-way (the file-size limit: works for root too) leaves the previous file
 * and no temporary. */
static void failed_write_leaves_the_previous_file_and_no_temporary(void **state)
{
    (void)state;
    const char *target = tmp("big.csv");
    write_all(target, "previous,content\n");
    struct rlimit old, lim;
    assert_int_equal(getrlimit(RLIMIT_FSIZE, &old), 0);
    void (*prev)(int) = signal(SIGXFSZ, SIG_IGN);
    lim = old;
    lim.rlim_cur = 4096;
    assert_int_equal(setrlimit(RLIMIT_FSIZE, &lim), 0);
    cli_out o;
    const int opened = cli_out_open(&o, "test", target);
    for (int k = 0; opened == 0 && k < 10000; ++k)
        cli_out_printf(&o, "%d,%d,%d\n", k, k * k, k * 7);
    const int code = opened == 0 ? cli_out_close(&o) : -1;
    assert_int_equal(setrlimit(RLIMIT_FSIZE, &old), 0);
    signal(SIGXFSZ, prev);
    assert_int_equal(opened, 0);
    assert_int_equal(code, VDS_EXIT_IO);
    assert_int_equal(o.err, EFBIG);
    char *now = read_all(target);
    assert_string_equal(now, "previous,content\n");
    free(now);
    assert_int_equal(count_prefixed(tmp_dir, ".big.csv."), 0);
}

/* A symbolic link stays a link: the file it leads to is replaced (atomically, in its folder), or
 * created when the link dangles. */
static void links_are_written_through(void **state)
{
    (void)state;
    const char *target = tmp("real.csv"), *link = tmp("link.csv");
    write_all(target, "old\n");
    assert_int_equal(symlink(target, link), 0);
    cli_out o;
    assert_int_equal(cli_out_open(&o, "test", link), 0);
    cli_out_puts(&o, "new\n");
    assert_int_equal(cli_out_close(&o), VDS_EXIT_OK);
    struct stat st;
    assert_int_equal(lstat(link, &st), 0);
    assert_true(S_ISLNK(st.st_mode));
    char *now = read_all(target);
    assert_string_equal(now, "new\n");
    free(now);
    const char *dangling = tmp("dangling.csv"), *created = tmp("created.csv");
    assert_int_equal(symlink("created.csv", dangling), 0); /* relative to the link's folder */
    assert_int_equal(cli_out_open(&o, "test", dangling), 0);
    cli_out_puts(&o, "made\n");
    assert_int_equal(cli_out_close(&o), VDS_EXIT_OK);
    now = read_all(created);
    assert_string_equal(now, "made\n");
    free(now);
    assert_int_equal(count_prefixed(tmp_dir, ".created.csv."), 0);
    /* a file name near the file system's limit still gets a temporary */
    char name[256];
    memset(name, 'f', 250);
    snprintf(name + 250, sizeof name - 250, ".csv");
    assert_int_equal(cli_out_open(&o, "test", tmp(name)), 0);
    cli_out_puts(&o, "long\n");
    assert_int_equal(cli_out_close(&o), VDS_EXIT_OK);
    now = read_all(tmp(name));
    assert_string_equal(now, "long\n");
    free(now);
}

static void unwritable_targets_fail_cleanly(void **state)
{
    (void)state;
    cli_out o;
    assert_int_equal(cli_out_open(&o, "test", tmp("no-such-folder/x.csv")), -1);
    assert_int_equal(cli_out_open(&o, "test", tmp_dir), -1); /* a folder */
    /* a device is written directly, and its failure is reported at close */
    assert_int_equal(cli_out_open(&o, "test", "/dev/full"), 0);
    cli_out_puts(&o, "x\n");
    assert_int_equal(cli_out_close(&o), VDS_EXIT_IO);
    assert_int_equal(o.err, ENOSPC);
    /* a path that cannot be a file name at all */
    static char longpath[CLI_PATH_MAX + 16];
    memset(longpath, 'a', sizeof longpath - 1);
    assert_int_equal(cli_out_open(&o, "test", longpath), -1);
    assert_int_equal(cli_mkdir_p(longpath), -1);
    assert_int_equal(errno, ENAMETOOLONG);
}

int main(void)
{
    const struct CMUnitTest tests[] = {
        cmocka_unit_test(csv_fields_follow_rfc4180),
        cmocka_unit_test(html_escapes_markup_and_quotes),
        cmocka_unit_test(markdown_cells_stay_cells),
        cmocka_unit_test(gnuplot_strings_are_single_quoted),
        cmocka_unit_test(terminal_text_has_no_control_characters),
        cmocka_unit_test(numbers_never_show_minus_zero_or_nan),
        cmocka_unit_test(series_csv_header_survives_hostile_wheel_names),
        cmocka_unit_test(envelope_is_every_step_of_each_bin),
        cmocka_unit_test(gnuplot_runs_no_code_from_names),
        cmocka_unit_test(drive_figures_run_no_code_from_names),
        cmocka_unit_test(atomic_file_replaces_the_previous_one_whole),
        cmocka_unit_test(failed_write_leaves_the_previous_file_and_no_temporary),
        cmocka_unit_test(links_are_written_through),
        cmocka_unit_test(unwritable_targets_fail_cleanly),
    };
    gsl_set_error_handler_off();
    snprintf(tmp_dir, sizeof tmp_dir, "/tmp/vds_test_writers_XXXXXX");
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
