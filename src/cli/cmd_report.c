/* vds report: the paper's whole study in one folder: data (CSV), figures (gnuplot: scripts, SVG,
 * PNG), report.md, a self-contained report.html and report.json. The study is computed by
 * libvds (vds/study.h); this file runs it and hands it to the writers, each of which writes its
 * files atomically (no partial file, a failed rerun leaves the previous files as they were). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_common.h"
#include "escape.h"
#include "commands.h"
#include "outputs.h"
#include "report_doc.h"
#include "report_drive_figures.h"
#include "report_figures.h"
#include "report_writers.h"
#include "vds/study.h"

typedef struct {
    cli_vehicle_opt vehicle;
    cli_course_opt course;
    const char *out;
    long points;
    int norm;
    const char *axles;
    int no_figures, quiet, compare_paper, no_drive;
    double drive_distance, drive_speed, drive_power, drive_circle;
} report_args;

static const cli_choice report_norm_choices[] = {
    {"power", VDS_NORM_POWER, 0}, {"mean-speed", VDS_NORM_MEAN_SPEED, 0},
    {"ratio-sum", VDS_NORM_RATIO_SUM, 0}, {NULL, 0, 0},
};

enum { ENVELOPE_BINS = 1000 };

static const cli_opt report_opts[] = {
    {.name = "out", .kind = CLI_TEXT, .offset = offsetof(report_args, out), .metavar = "DIR",
     .help = "output folder, created if needed", .sval = "out/report"},
    CLI_VEHICLE_OPTIONS(report_args, vehicle),
    CLI_COURSE_OPTIONS(report_args, course),
    {.name = "runs", .kind = CLI_WHOLE, .offset = offsetof(report_args, course.runs),
     .metavar = "N", .help = "Monte Carlo runs (seeds S .. S+N-1); 1: none", .dval = 20, .lo = 1,
     .hi = 100000},
    CLI_THREADS_OPTION(report_args, course),
    {.name = "points", .kind = CLI_WHOLE, .offset = offsetof(report_args, points), .metavar = "N",
     .help = "grid points of the sweeps", .dval = 381, .lo = 3, .hi = 1000000},
    {.name = "norm", .kind = CLI_CHOICE, .offset = offsetof(report_args, norm), .metavar = "NAME",
     .help = "the budget of the course, its figures and the Monte Carlo (every budget is in the "
             "fair comparison)", .ival = VDS_NORM_POWER, .choices = report_norm_choices},
    {.name = "axles", .kind = CLI_TEXT, .offset = offsetof(report_args, axles), .metavar = "GROUPS",
     .help = "the sweeps' axle groups for u1 and u2 (as vds sweep --axles)", .sval = "1:2",
     .allowed = "two groups A[,A...]:B[,B...] of the vehicle's axle numbers, no axle in both"},
    {.name = "compare-paper", .kind = CLI_SET, .offset = offsetof(report_args, compare_paper),
     .help = "set the paper's values beside ours for any vehicle (default: only for the paper's "
             "vehicle, the preset paper-4x4 or a file equal to it)"},
    {.name = "no-drive", .kind = CLI_SET, .offset = offsetof(report_args, no_drive),
     .help = "skip the time-domain part (vds drive: every driveline in each mode on the nsl "
             "straight, a circle and the --terrain)"},
    {.name = "drive-distance", .kind = CLI_REAL, .offset = offsetof(report_args, drive_distance),
     .metavar = "M", .help = "length of each time-domain run [m]", .dval = 300.0, .lo = 0.0,
     .lo_open = 1, .hi = 1e5},
    {.name = "drive-speed", .kind = CLI_REAL, .offset = offsetof(report_args, drive_speed),
     .metavar = "V", .help = "the speed the time-domain driver holds in mode speed [m/s]",
     .dval = 3.5, .lo = 0.2, .hi = 30.0},
    {.name = "drive-power", .kind = CLI_REAL, .offset = offsetof(report_args, drive_power),
     .metavar = "P", .help = "the motors' total power held in mode power [W]", .dval = 50000.0,
     .lo = 1.0, .hi = 1e7},
    {.name = "drive-circle", .kind = CLI_REAL, .offset = offsetof(report_args, drive_circle),
     .metavar = "R", .help = "radius of the time-domain part's circle (a left turn) [m]",
     .dval = 12.0, .lo = 2.0, .hi = 1e6},
    {.name = "no-figures", .kind = CLI_SET, .offset = offsetof(report_args, no_figures),
     .help = "do not run gnuplot (the scripts are still written)"},
    {.name = "quiet", .kind = CLI_SET, .offset = offsetof(report_args, quiet),
     .help = "no progress on the terminal (there is none when stderr is not one)"},
};

static const cli_exit_doc report_exits[] = {
    {0, cli_exit_ok},
    {1, cli_exit_usage},
    {2, cli_exit_input},
    {3, "a driveline cannot move on the course at all (immobilized, infeasible or "
        "motor-limited at every step); the report is written (the time-domain part reports its runs and does not "
        "change the exit code)"},
    {4, "a file cannot be read or written (the previous files stay as they were), out of "
        "memory, or gnuplot missing or failing (install gnuplot-nox, or use --no-figures)"},
    {5, "a solver of the quasi-static study did not converge (with valid input, a bug: please "
        "report it); a time-domain run that diverges is marked in its table instead"},
};

static const cli_command report_cmd = {
    "report",
    "Runs the paper's whole study for a vehicle (default paper-4x4 on nsl), fair comparisons\n"
    "first: a summary; the VDS's gain over open differentials, locked ratios and equal slip for\n"
    "every normalization (power: equal power, the default; mean-speed; ratio-sum, the paper's\n"
    "Case III reading); the cap at equal mean wheel speed; the Table 1 cases with Figs. 2-6 and\n"
    "Table 2; the course with Figs. 8-13 (the first second, and the whole course as envelopes),\n"
    "Tables 3-4 and Eq. (31) both ways; a Monte Carlo of the gains; the warnings. For the paper's\n"
    "vehicle (or with --compare-paper) each paper value stands beside ours, with what is\n"
    "reproduced, what is not and why. Then the time-domain vehicle (vds drive; --no-drive skips\n"
    "it): every driveline in each mode (fixed-omega0, speed, power) on the nsl straight, a circle\n"
    "and the --terrain given, with figures of speed, slip, torques and the path.\n"
    "Writes into DIR: every data set as CSV, every figure as a\n"
    "gnuplot script (edit and rerun it there), SVG and PNG, report.md, a self-contained\n"
    "report.html (figures inline) and report.json. Every file is written whole or not at all.\n",
    report_opts, CLI_COUNT(report_opts), report_exits, CLI_COUNT(report_exits)};

static void stage(const char *what, void *ctx) { out_progress_step(ctx, what); }

/* A file of the folder: dir/name into path; an exit code (the path may be too long). */
static int path_in(const char *dir, const char *name, char *path, size_t cap)
{
    if (cli_join_path(path, cap, dir, name) == 0)
        return VDS_EXIT_OK;
    fprintf(stderr, "vds report: %s/%s: cannot write: %s\n", dir, name, strerror(ENAMETOOLONG));
    return VDS_EXIT_IO;
}

/* Every CSV file of the folder. */
static int write_data(const char *dir, const vds_study *s, const vds_vehicle_spec *veh,
                      size_t n_window)
{
    char path[CLI_PATH_MAX], name[64];
    int code = VDS_EXIT_OK;
    for (int k = 0; k < 3 && code == VDS_EXIT_OK; ++k) {
        snprintf(name, sizeof name, "sweep-case-%s.csv", out_case_name(s->sweeps[k].sweep.which));
        if ((code = path_in(dir, name, path, sizeof path)) == VDS_EXIT_OK)
            code = out_sweep_csv("report", path, &s->sweeps[k]);
    }
    if (code == VDS_EXIT_OK && (code = path_in(dir, "course-1s.csv", path, sizeof path)) == VDS_EXIT_OK)
        code = out_series_csv("report", path, veh, &s->course, 0, n_window, 1);
    if (code == VDS_EXIT_OK &&
        (code = path_in(dir, "course-envelope.csv", path, sizeof path)) == VDS_EXIT_OK)
        code = out_envelope_csv("report", path, veh, &s->course, ENVELOPE_BINS);
    if (code == VDS_EXIT_OK && s->mc_runs &&
        (code = path_in(dir, "monte-carlo-runs.csv", path, sizeof path)) == VDS_EXIT_OK)
        code = out_runs_csv("report", path, s->mc_runs, s->config.runs);
    if (code == VDS_EXIT_OK)
        code = report_write_drive_data("report", dir, &s->drive);
    return code;
}

/* The gnuplot scripts (the exit code is theirs), and the pictures unless no_figures; *drawn
 * says whether they were drawn, *failed whether gnuplot failed (after a message). */
static int write_figures(const char *dir, const vds_study *s, const vds_vehicle_spec *veh,
                         const vds_terrain_spec *ter, double window_m, int no_figures,
                         const out_progress *prog, int *drawn, int *failed)
{
    report_fig_ctx fc;
    memset(&fc, 0, sizeof fc);
    fc.vehicle = veh->name;
    fc.n_wheels = veh->model.n;
    for (size_t i = 0; i < veh->model.n && i < VDS_MAX_WHEELS; ++i) {
        fc.wheel_names[i] = veh->info[i].name;
        fc.r0_m[i] = veh->model.wheel[i].r0_m;
    }
    fc.terrain = ter->name;
    fc.norm = vds_normalization_name(s->config.norm);
    fc.seed = s->course.config.seed;
    fc.course = &s->course;
    fc.sweeps = s->sweeps;
    fc.window_m = window_m;
    fc.eta_max = s->values.eta_max;
    fc.u1_opt = s->values.u1_mo;
    fc.s_dv_min = s->values.s_dv_min;
    fc.eta_I_from = s->explain.eta_I_from;
    fc.eta_I_to = s->explain.eta_I_to;
    fc.eta_II_from = s->explain.eta_II_from;
    fc.eta_II_to = s->explain.eta_II_to;
    *drawn = *failed = 0;
    int code = report_write_figure_scripts("report", dir, &fc);
    if (code == VDS_EXIT_OK)
        code = report_write_drive_figure_scripts("report", dir, &s->drive);
    if (code != VDS_EXIT_OK || no_figures)
        return code;
    out_progress_step(prog, "figures (gnuplot)");
    const size_t n_main = report_figure_count(), n_drive = report_drive_figure_count(&s->drive);
    for (size_t k = 0; k < n_main + n_drive; ++k) {
        char name[128], title[200];
        if (k < n_main)
            report_figure_info(k, name, sizeof name, title, sizeof title);
        else
            report_drive_figure_info(&s->drive, k - n_main, name, sizeof name, title, sizeof title);
        const int rc = report_run_gnuplot(dir, name);
        if (rc != 0) {
            fprintf(stderr, "vds report: %s/%s.gp: gnuplot %s; install gnuplot-nox, or use "
                            "--no-figures\n", dir, name, rc == 127 ? "was not found" : "failed");
            *failed = 1;
            return VDS_EXIT_OK;
        }
    }
    *drawn = 1;
    return VDS_EXIT_OK;
}

/* Writes the whole folder from the study; *drawn: the figures were drawn; *failed: gnuplot
 * failed (everything else is written then). Returns an exit code. */
static int write_report(const report_args *a, const vds_study *s, const vds_vehicle_spec *veh,
                        const vds_terrain_spec *ter, const out_progress *prog, int *drawn,
                        int *failed)
{
    const char *dir = a->out;
    const double window_m = s->values.V_a_star_m_s * 1.0; /* the first second */
    const size_t n_window = (size_t)ceil(window_m / s->course.config.dx_m) + 1;
    *drawn = *failed = 0;
    int code = write_data(dir, s, veh, n_window);
    if (code == VDS_EXIT_OK)
        code = write_figures(dir, s, veh, ter, window_m, a->no_figures, prog, drawn, failed);
    if (code != VDS_EXIT_OK)
        return code;
    rep_doc *doc = malloc(sizeof *doc);
    if (!doc) {
        fprintf(stderr, "vds report: out of memory\n");
        return VDS_EXIT_IO;
    }
    const size_t bins = s->course.n_points < ENVELOPE_BINS ? s->course.n_points : ENVELOPE_BINS;
    const rep_context ctx = {veh, ter, bins, *drawn};
    rep_doc_build(doc, s, &ctx);
    char path[CLI_PATH_MAX];
    if ((code = path_in(dir, "report.json", path, sizeof path)) == VDS_EXIT_OK)
        code = report_write_json("report", path, s, doc, veh, ter);
    if (code == VDS_EXIT_OK && (code = path_in(dir, "report.md", path, sizeof path)) == VDS_EXIT_OK)
        code = report_write_md("report", path, doc);
    if (code == VDS_EXIT_OK && (code = path_in(dir, "report.html", path, sizeof path)) == VDS_EXIT_OK)
        code = report_write_html("report", path, dir, doc);
    free(doc);
    return code;
}

/* Exit code 3 with a message when a driveline of the course cannot move at all. */
static int stuck(const vds_study *s)
{
    int code = VDS_EXIT_OK;
    for (int d = 0; d < VDS_N_DRIVELINES; ++d)
        if (out_driveline_stuck(&s->course, d)) {
            fprintf(stderr, "vds report: the %s driveline cannot move on this course: immobilized, "
                            "infeasible or motor-limited at every one of its %zu steps\n",
                    vds_driveline_name(d), s->course.n_points);
            code = VDS_EXIT_PHYSICS;
        }
    return code;
}

int cmd_report(cli_out *so, int argc, char **argv)
{
    report_args a;
    const int parsed = cli_parse(&report_cmd, so, argc, argv, &a);
    if (parsed != CLI_PARSED)
        return parsed == CLI_HELP ? VDS_EXIT_OK : VDS_EXIT_USAGE;
    if (cli_check_last_seed("report", a.course.seed, a.course.runs) != VDS_EXIT_OK)
        return VDS_EXIT_USAGE;
    vds_vehicle_spec veh;
    vds_terrain_spec ter;
    int code = cli_load_vehicle("report", &a.vehicle, &veh);
    if (code != VDS_EXIT_OK)
        return code;
    vds_sweep groups = vds_sweep_paper(&veh, VDS_CASE_I);
    char why[256];
    if (vds_sweep_parse_groups(a.axles, veh.geometry.n_axles, groups.group, why, sizeof why) != 0) {
        fprintf(stderr, "vds report: option --axles: %s: %s; allowed: two groups A[,A...]:B[,B...] "
                        "of axle numbers 1 to %d (e.g. 1:2, 1,2:3,4), no axle in both\n",
                out_quote(a.axles).s, why, veh.geometry.n_axles);
        return VDS_EXIT_USAGE;
    }
    if (vds_sweep_check_groups(&veh, &groups) != 0) {
        fprintf(stderr, "vds report: option --axles: %s: every axle of a group needs a wheel of "
                        "the vehicle (field wheels[].axle)\n", out_quote(a.axles).s);
        return VDS_EXIT_USAGE;
    }
    if ((code = cli_load_course("report", &a.course, &veh, &ter)) != VDS_EXIT_OK)
        return code;
    if (cli_mkdir_p(a.out) != 0) {
        const int err = errno;
        if (strlen(a.out) > 200)
            fprintf(stderr, "vds report: option --out: '%.60s...' (%zu characters): cannot create "
                            "the folder: %s\n", cli_text(a.out).s, strlen(a.out), strerror(err));
        else
            fprintf(stderr, "vds report: option --out: '%s': cannot create the folder: %s\n",
                    cli_text(a.out).s, strerror(err));
        return VDS_EXIT_IO;
    }
    gsl_set_error_handler_off();
    vds_study_config cfg = vds_study_config_default();
    cli_course_to_config(&a.course, &cfg.course);
    cfg.runs = (size_t)a.course.runs;
    cfg.threads = (int)a.course.threads;
    cfg.points = (int)a.points;
    cfg.norm = (vds_normalization)a.norm;
    cfg.compare_paper = a.compare_paper ? 1 : -1;
    cfg.group[0] = groups.group[0];
    cfg.group[1] = groups.group[1];
    cfg.drive.enabled = !a.no_drive;
    cfg.drive.distance_m = a.drive_distance;
    cfg.drive.speed_m_s = a.drive_speed;
    cfg.drive.power_W = a.drive_power;
    cfg.drive.circle_radius_m = a.drive_circle;
    cfg.drive.own_terrain = a.course.terrain_file != NULL;
    out_progress prog = out_progress_start("report", a.quiet);
    out_progress mc = out_progress_start("report: Monte Carlo", a.quiet);
    const vds_study_progress progress = {stage, &prog, out_progress_fn(&mc), &mc};
    vds_study s;
    const vds_status st = vds_study_run(&veh, &ter, &cfg, &progress, &s);
    if (st != VDS_OK) {
        fprintf(stderr, "vds report: %s (the study could not be computed)\n", vds_status_message(st));
        return cli_exit_for_status(st);
    }
    if (s.mc_runs)
        out_progress_end(&mc);
    out_warnings_print("report", &s.warnings);
    int drawn = 0, gnuplot_failed = 0;
    code = write_report(&a, &s, &veh, &ter, &prog, &drawn, &gnuplot_failed);
    const int physics = stuck(&s);
    vds_study_free(&s);
    if (code != VDS_EXIT_OK)
        return code;
    if (!a.quiet)
        cli_out_printf(so, "report written to %s/report.html and %s/report.md%s\n", a.out, a.out,
                       drawn ? "" : " (without figures)");
    return gnuplot_failed ? VDS_EXIT_IO : physics;
}
