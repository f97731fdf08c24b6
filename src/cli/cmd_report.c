/* vds report: the paper's whole study in one folder: data (CSV), figures (gnuplot: scripts, SVG,
 * PNG), report.md, a self-contained report.html and report.json. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "cli_common.h"
#include "commands.h"
#include "outputs.h"
#include "report_figures.h"
#include "vds/simulate.h"

static const char *const report_help =
    "usage: vds report [--out DIR] [--vehicle FILE | --preset NAME]\n"
    "                  [--terrain FILE | --terrain-preset NAME] [--distance M] [--step M]\n"
    "                  [--seed S] [--runs N] [--threads T] [--points N] [--no-figures] [--quiet]\n"
    "\n"
    "Runs the paper's whole study on the built-in defaults (paper-4x4 on nsl): the Table 1\n"
    "cases and Figs. 2-6, Table 2, the 1000 m course with Figs. 8-13 (the first second and the\n"
    "whole course), Tables 3-4 and Eq. (31), the VDS for every normalization, and a Monte Carlo\n"
    "of the gain. Writes into DIR: every data set as CSV, every figure as a gnuplot script (edit\n"
    "and rerun it there), SVG and PNG, report.md, a self-contained report.html (figures inline)\n"
    "and report.json; each paper value stands beside ours with the deviation.\n"
    "\n"
    "  --out DIR             output folder, created if needed; default out/report\n"
    "  --vehicle, --preset   the vehicle; default paper-4x4\n"
    "  --terrain, --terrain-preset  the terrain; default nsl\n"
    "  --distance M          course length [m]; default 1000\n"
    "  --step M              step [m]; default 0.02\n"
    "  --seed S              terrain seed; default 1\n"
    "  --runs N              Monte Carlo runs (seeds S..S+N-1), 1 to 100000; default 20\n"
    "  --threads T           threads for the Monte Carlo; default all cores\n"
    "  --points N            grid points of the sweeps; default 381\n"
    "  --no-figures          do not run gnuplot (the scripts are still written)\n"
    "  --quiet               no progress on the terminal (there is none when stderr is not one)\n"
    "  --help                this text\n"
    "\n"
    "Exit codes: 0 ok, 1 usage, 2 invalid input, 3 the vehicle cannot move, 4 I/O (or gnuplot\n"
    "missing: install gnuplot-nox, or use --no-figures).\n";

/* One line of a paper-versus-vds table. */
typedef struct {
    const char *quantity;
    double paper;
    double ours;
    int decimals;
    const char *note;
} cmp_row;

static int mkdir_p(const char *path)
{
    char buf[1024];
    if (strlen(path) >= sizeof buf)
        return -1;
    snprintf(buf, sizeof buf, "%s", path);
    for (char *p = buf + 1; *p; ++p)
        if (*p == '/') {
            *p = '\0';
            if (mkdir(buf, 0777) != 0 && errno != EEXIST)
                return -1;
            *p = '/';
        }
    return mkdir(buf, 0777) != 0 && errno != EEXIST ? -1 : 0;
}

static void join(char *out, size_t cap, const char *dir, const char *file)
{
    snprintf(out, cap, "%s/%s", dir, file);
}

/* eta at the swept parameter p of a sweep. */
static double eta_at(const vds_vehicle_spec *spec, const vds_sweep *sw, double p)
{
    vds_state st;
    return vds_sweep_evaluate(spec, sw, p, &st) == VDS_OK ? st.eta_vmp : NAN;
}

static double zero_at(const vds_zero_force *z, int nz, int axle, int nth)
{
    for (int i = 0; i < nz; ++i)
        if (z[i].axle == axle && nth-- == 0)
            return z[i].p;
    return NAN;
}

/* A number for a table, or "n/a". */
static const char *fmt(char *buf, size_t cap, double v, int decimals)
{
    if (isfinite(v))
        snprintf(buf, cap, "%.*f", decimals, v);
    else
        snprintf(buf, cap, "n/a");
    return buf;
}

static void table_md(FILE *f, const char *title, const cmp_row *rows, size_t n)
{
    fprintf(f, "\n**%s**\n\n| quantity | paper | vds | deviation | relative |\n|---|---|---|---|---|\n", title);
    for (size_t k = 0; k < n; ++k) {
        char a[64], b[64], c[64], d[64];
        const double dev = rows[k].ours - rows[k].paper;
        fprintf(f, "| %s | %s | %s | %s | %s |\n", rows[k].quantity,
                fmt(a, sizeof a, rows[k].paper, rows[k].decimals),
                fmt(b, sizeof b, rows[k].ours, rows[k].decimals + 2),
                fmt(c, sizeof c, dev, rows[k].decimals + 2),
                isfinite(dev) && rows[k].paper != 0.0 ? (snprintf(d, sizeof d, "%+.2f %%", 100.0 * dev / fabs(rows[k].paper)), d) : "n/a");
    }
    for (size_t k = 0; k < n; ++k)
        if (rows[k].note)
            fprintf(f, "\n%s: %s\n", rows[k].quantity, rows[k].note);
}

static void html_escape(FILE *f, const char *s)
{
    for (; *s; ++s) {
        if (*s == '<')
            fputs("&lt;", f);
        else if (*s == '>')
            fputs("&gt;", f);
        else if (*s == '&')
            fputs("&amp;", f);
        else
            fputc(*s, f);
    }
}

static void table_html(FILE *f, const char *title, const cmp_row *rows, size_t n)
{
    fprintf(f, "<h3>");
    html_escape(f, title);
    fprintf(f, "</h3>\n<table><tr><th>quantity</th><th>paper</th><th>vds</th><th>deviation</th><th>relative</th></tr>\n");
    for (size_t k = 0; k < n; ++k) {
        char a[64], b[64], c[64], d[64] = "n/a";
        const double dev = rows[k].ours - rows[k].paper;
        if (isfinite(dev) && rows[k].paper != 0.0)
            snprintf(d, sizeof d, "%+.2f %%", 100.0 * dev / fabs(rows[k].paper));
        fprintf(f, "<tr><td>");
        html_escape(f, rows[k].quantity);
        fprintf(f, "</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td></tr>\n",
                fmt(a, sizeof a, rows[k].paper, rows[k].decimals),
                fmt(b, sizeof b, rows[k].ours, rows[k].decimals + 2),
                fmt(c, sizeof c, dev, rows[k].decimals + 2), d);
    }
    fprintf(f, "</table>\n");
    for (size_t k = 0; k < n; ++k)
        if (rows[k].note) {
            fprintf(f, "<p class=\"note\">");
            html_escape(f, rows[k].quantity);
            fprintf(f, ": ");
            html_escape(f, rows[k].note);
            fprintf(f, "</p>\n");
        }
}

/* Copies an SVG file's <svg ...> element into f; 0 if it was there. */
static int inline_svg(FILE *f, const char *path)
{
    FILE *in = fopen(path, "r");
    if (!in)
        return -1;
    char line[8192];
    int started = 0;
    while (fgets(line, sizeof line, in)) {
        if (!started) {
            char *at = strstr(line, "<svg");
            if (!at)
                continue;
            started = 1;
            fputs(at, f);
        } else {
            fputs(line, f);
        }
    }
    fclose(in);
    return started ? 0 : -1;
}

typedef struct {
    const char *name;
    double eta, V, gain, dF, alpha, target;
} norm_row;

int cmd_report(int argc, char **argv)
{
    cli_args a;
    cli_vehicle_opt vo = {NULL, NULL};
    const char *out = "out/report";
    vds_sim_config cfg = vds_sim_config_default();
    cli_course_opt co = cli_course_defaults(20);
    long points = 381;
    int quiet = 0, figures = 1, r;
    cli_args_init(&a, "report", argc, argv);
    while ((r = cli_next(&a)) > 0) {
        const int v = cli_common_option(&a, &vo, report_help);
        if (v < 0)
            return VDS_EXIT_USAGE;
        if (v == 2)
            return VDS_EXIT_OK;
        if (v > 0)
            continue;
        if (cli_is(&a, "--quiet") || cli_is(&a, "--no-figures")) {
            if (!cli_no_value(&a))
                return VDS_EXIT_USAGE;
            if (cli_is(&a, "--quiet"))
                quiet = 1;
            else
                figures = 0;
            continue;
        }
        const char *val = cli_value(&a);
        if (!val)
            return VDS_EXIT_USAGE;
        const int course = cli_course_option(&a, val, &co);
        if (course < 0)
            return VDS_EXIT_USAGE;
        if (course > 0)
            continue;
        if (cli_is(&a, "--out"))
            out = val;
        else if (cli_is(&a, "--points")) {
            if (!cli_parse_int("report", "--points", val, 3, 1000000, &points))
                return VDS_EXIT_USAGE;
        } else {
            return cli_unknown(&a);
        }
    }
    if (r < 0)
        return VDS_EXIT_USAGE;
    cli_course_to_config(&co, &cfg);
    const long runs = co.runs, threads = co.threads;
    vds_vehicle_spec veh;
    int code = cli_load_vehicle("report", &vo, &veh);
    if (code != VDS_EXIT_OK)
        return code;
    if (vds_sweep_check_axles(&veh) != 0) {
        fprintf(stderr, "vds report: the vehicle needs wheels on axles 1 and 2 (field wheels[].axle)\n");
        return VDS_EXIT_INPUT;
    }
    vds_terrain_spec ter;
    if ((code = cli_load_course("report", &co, &veh, &ter)) != VDS_EXIT_OK)
        return code;
    if (mkdir_p(out) != 0) {
        fprintf(stderr, "vds report: %s: cannot create the folder: %s\n", out, strerror(errno));
        return VDS_EXIT_IO;
    }
    gsl_set_error_handler_off();
    out_progress prog = out_progress_start("report", quiet);
    char path[1200];
    cJSON *json = cJSON_CreateObject();
    cJSON *jsweeps = cJSON_AddObjectToObject(json, "sweeps");

    /* 1. Table 1 cases: Figs. 2-6 data, Table 2, zero-force ratios */
    out_progress_step(&prog, "sweeps of Table 1 (Figs. 2-6, Table 2)");
    const int np = (int)points;
    vds_sweep sws[3];
    vds_sweep_optimum opts[3];
    vds_zero_force zf[3][64];
    int nzf[3];
    for (int k = 0; k < 3; ++k) {
        sws[k] = vds_sweep_paper(&veh, (vds_sweep_case)(k + 1));
        char name[64];
        snprintf(name, sizeof name, "sweep-case-%s.csv", out_case_name(sws[k].which));
        join(path, sizeof path, out, name);
        if ((code = out_sweep_csv(path, &veh, &sws[k], np)) != VDS_EXIT_OK) {
            cJSON_Delete(json);
            return code;
        }
        opts[k] = vds_sweep_maximize(&veh, &sws[k], np, 1e-10);
        nzf[k] = vds_sweep_zero_forces(&veh, &sws[k], np, 1e-10, zf[k], 64);
        cJSON_AddItemToObject(jsweeps, out_case_name(sws[k].which),
                              out_sweep_json(&veh, &sws[k], np, &opts[k], zf[k], nzf[k]));
    }
    const double zI_front = zero_at(zf[0], nzf[0], 1, 0), zI_rear = zero_at(zf[0], nzf[0], 2, 0);
    const double zII_rear = zero_at(zf[1], nzf[1], 2, 0), zII_front = zero_at(zf[1], nzf[1], 1, 0);
    const double incI = 100.0 * (eta_at(&veh, &sws[0], zI_rear) / eta_at(&veh, &sws[0], zI_front) - 1.0);
    const double incII = 100.0 * (eta_at(&veh, &sws[1], zII_front) / eta_at(&veh, &sws[1], zII_rear) - 1.0);

    /* 2. The course, VDS ratio-sum, with the series (Figs. 8-13, Tables 3-4, Eq. 31) */
    out_progress_step(&prog, "the course, three drivelines (Figs. 8-13, Tables 3-4, Eq. 31)");
    vds_sim_result sim;
    cfg.keep_series = 1;
    cfg.norm = VDS_NORM_RATIO_SUM;
    if (vds_simulate(&veh, &ter, &cfg, &sim) != 0) {
        fprintf(stderr, "vds report: out of memory or invalid course\n");
        cJSON_Delete(json);
        return VDS_EXIT_IO;
    }
    const double V_a_star = veh.model.omega0_rad_s * vds_rolling_radius_base(&veh.model);
    const double window_m = V_a_star * 1.0;
    const size_t n_window = (size_t)ceil(window_m / cfg.dx_m) + 1;
    const size_t stride = sim.n_points > 2000 ? (sim.n_points + 1999) / 2000 : 1;
    join(path, sizeof path, out, "course-1s.csv");
    code = out_series_csv(path, &veh, &sim, 0, n_window, 1);
    join(path, sizeof path, out, "course-all.csv");
    if (code == VDS_EXIT_OK)
        code = out_series_csv(path, &veh, &sim, 0, sim.n_points, stride);
    if (code != VDS_EXIT_OK) {
        vds_sim_result_free(&sim);
        cJSON_Delete(json);
        return code;
    }
    cfg.keep_series = 0;
    cJSON_AddItemToObject(json, "simulation", out_sim_json(&veh, &ter, &sim, NULL));
    const vds_sim_stats *so = &sim.stats[VDS_DRIVELINE_OPEN], *sv = &sim.stats[VDS_DRIVELINE_VDS];

    /* 3. The VDS under every normalization, and the ratio sum that gives the paper's 1.0462 */
    out_progress_step(&prog, "the VDS under each normalization");
    cJSON *jnorm = cJSON_AddObjectToObject(json, "normalizations");
    norm_row nrows[4];
    const vds_normalization norms[3] = {VDS_NORM_RATIO_SUM, VDS_NORM_MEAN_SPEED, VDS_NORM_POWER};
    const double n_wheels = (double)veh.model.n;
    for (int k = 0; k < 4; ++k) {
        vds_sim_config c = cfg;
        c.drivelines = (1u << VDS_DRIVELINE_OPEN) | (1u << VDS_DRIVELINE_VDS);
        c.norm = k < 3 ? norms[k] : VDS_NORM_RATIO_SUM;
        if (k == 3) /* eta scales as 1/U: the U at which the VDS mean is the paper's */
            c.norm_target = n_wheels * veh.model.u_fd * nrows[0].eta / 1.0462;
        vds_sim_result rr;
        if (vds_simulate(&veh, &ter, &c, &rr) != 0) {
            vds_sim_result_free(&sim);
            cJSON_Delete(json);
            return VDS_EXIT_IO;
        }
        const vds_sim_stats *s = &rr.stats[VDS_DRIVELINE_VDS];
        nrows[k].name = k < 3 ? vds_normalization_name(norms[k]) : "ratio-sum at the paper's scale";
        nrows[k].eta = s->eta_mean;
        nrows[k].V = s->V_mean;
        nrows[k].gain = rr.gain_percent;
        nrows[k].dF = s->dF_LR_max_all_N;
        nrows[k].alpha = s->alpha_max_deg;
        nrows[k].target = k == 3 ? c.norm_target
                          : k == 0 ? n_wheels * veh.model.u_fd
                          : k == 1 ? n_wheels / veh.model.u_fd : NAN;
        cJSON *o = out_sim_json(&veh, &ter, &rr, NULL);
        cli_json_number(o, "normalization_target", nrows[k].target);
        cJSON_AddItemToObject(jnorm, k < 3 ? nrows[k].name : "ratio-sum-paper-scale", o);
    }

    /* 4. Monte Carlo of the gain */
    vds_mc_summary mc;
    memset(&mc, 0, sizeof mc);
    if (runs > 1) {
        vds_sim_result *all = calloc((size_t)runs, sizeof *all);
        out_progress mp = out_progress_start("report: Monte Carlo", quiet);
        if (!all || vds_monte_carlo(&veh, &ter, &cfg, (size_t)runs, (int)threads, all, &mc,
                                    out_progress_fn(&mp), &mp) != 0) {
            free(all);
            vds_sim_result_free(&sim);
            cJSON_Delete(json);
            fprintf(stderr, "vds report: out of memory in the Monte Carlo\n");
            return VDS_EXIT_IO;
        }
        out_progress_end(&mp);
        join(path, sizeof path, out, "monte-carlo-runs.csv");
        code = out_runs_csv(path, all, (size_t)runs);
        cJSON *m = out_sim_json(&veh, &ter, &all[0], &mc);
        cJSON_AddItemToObject(json, "monte_carlo", cJSON_DetachItemFromObject(m, "monte_carlo"));
        cJSON_Delete(m);
        free(all);
        if (code != VDS_EXIT_OK) {
            vds_sim_result_free(&sim);
            cJSON_Delete(json);
            return code;
        }
    }

    /* 5. Figures */
    report_fig_ctx fc;
    memset(&fc, 0, sizeof fc);
    fc.n_wheels = veh.model.n;
    for (size_t i = 0; i < veh.model.n && i < 16; ++i)
        fc.wheel_names[i] = veh.info[i].name;
    fc.terrain = ter.name;
    fc.norm = "ratio-sum";
    fc.seed = cfg.seed;
    fc.window_m = window_m;
    fc.eta_max = opts[2].eta_vmp;
    fc.u1_opt = opts[2].u1;
    fc.eta_open = so->eta_mean;
    fc.eta_vds = sv->eta_mean;
    fc.V_open = so->V_mean;
    fc.V_vds = sv->V_mean;
    if (report_write_figure_scripts(out, &fc) != 0) {
        fprintf(stderr, "vds report: %s: cannot write the figure scripts\n", out);
        vds_sim_result_free(&sim);
        cJSON_Delete(json);
        return VDS_EXIT_IO;
    }
    const size_t nfig = report_figure_count();
    int figures_ok = figures;
    if (figures) {
        out_progress_step(&prog, "figures (gnuplot)");
        for (size_t k = 0; k < nfig && figures_ok; ++k) {
            char name[128], title[160];
            report_figure_info(k, name, sizeof name, title, sizeof title);
            const int rc = report_run_gnuplot(out, name);
            if (rc != 0) {
                fprintf(stderr, "vds report: %s/%s.gp: gnuplot %s; install gnuplot-nox, or use "
                                "--no-figures\n", out, name,
                        rc == 127 ? "was not found" : "failed");
                figures_ok = 0;
            }
        }
    }

    /* 6. Tables: paper beside ours */
    const cmp_row t2[] = {
        {"eta_vmp^max", 0.880, opts[2].eta_vmp, 3, NULL},
        {"s_dv^min", 0.120, opts[2].s_dv, 3, NULL},
        {"u_1^mo", 4.774, opts[2].u1, 3, NULL},
        {"u_2^mo", 4.256, opts[2].u2, 3, NULL},
        {"s_d1^mo", 0.027, opts[2].s1, 3, NULL},
        {"s_d2^mo", 0.126, opts[2].s2, 3, NULL},
    };
    const cmp_row zeros[] = {
        {"Case I: front force zero at u_1", 5.14, zI_front, 2, NULL},
        {"Case I: rear force zero at u_1", 2.65, zI_rear, 2, NULL},
        {"Case II: rear force zero at u_2", 6.98, zII_rear, 2, NULL},
        {"Case II: front force zero at u_2", 3.60, zII_front, 2, NULL},
        {"Case I: eta increase between the boundaries [%]", 19.0, incI, 0, NULL},
        {"Case II: eta increase between the boundaries [%]", 42.0, incII, 0,
         "the paper's 42 % does not follow from its own boundaries 3.60 and 6.98: the model gives "
         "the increase in the vds column between them"},
    };
    const cmp_row t3[] = {
        {"mean eta_vmp, optimized (VDS)", 1.0462, sv->eta_mean, 4, NULL},
        {"mean eta_vmp, conventional (open differentials)", 0.8972, so->eta_mean, 4, NULL},
        {"percentage increase [%]", 16.61, sim.gain_percent, 2,
         "with the ratio-sum normalization (sum u_i = n u_fd); the paper's normalization is not "
         "stated, see the table of normalizations"},
    };
    const cmp_row t4[] = {
        {"mean V_x, optimized (VDS) [m/s]", 4.6771, sv->V_mean, 4, NULL},
        {"mean V_x, conventional [m/s]", 4.0109, so->V_mean, 4, NULL},
        {"percentage increase [%]", 16.61, sim.gain_V_percent, 2, NULL},
    };
    const cmp_row t31[] = {
        {"max left/right force difference, VDS [N]", 3900.0, sv->dF_LR_max_all_N, 0, NULL},
        {"alpha_max by Eq. (31) [deg]", 0.08, sv->alpha_max_deg, 2, NULL},
    };
    cJSON *jp = cJSON_AddArrayToObject(json, "paper_comparison");
    const cmp_row *groups[] = {t2, zeros, t3, t4, t31};
    const size_t sizes[] = {6, 6, 3, 3, 2};
    for (size_t g = 0; g < 5; ++g)
        for (size_t k = 0; k < sizes[g]; ++k) {
            cJSON *o = cJSON_CreateObject();
            cJSON_AddStringToObject(o, "quantity", groups[g][k].quantity);
            cli_json_number(o, "paper", groups[g][k].paper);
            cli_json_number(o, "vds", groups[g][k].ours);
            cli_json_number(o, "deviation", groups[g][k].ours - groups[g][k].paper);
            cJSON_AddItemToArray(jp, o);
        }

    /* report.json */
    join(path, sizeof path, out, "report.json");
    FILE *f = cli_open_output("report", path);
    char *text = cJSON_Print(json);
    cJSON_Delete(json);
    if (!f || !text) {
        free(text);
        if (f)
            fclose(f);
        vds_sim_result_free(&sim);
        return VDS_EXIT_IO;
    }
    fputs(text, f);
    fputc('\n', f);
    free(text);
    if ((code = cli_close_output("report", path, f)) != VDS_EXIT_OK) {
        vds_sim_result_free(&sim);
        return code;
    }

    /* report.md and report.html */
    char intro[1024];
    snprintf(intro, sizeof intro,
             "Vehicle %s, terrain %s, course %.6g m in steps of %.6g m (%zu points), seed %lu, "
             "omega_0 = %.4f rad/s (V_a* = %.4f m/s), VDS normalization ratio-sum (sum u_i = %.4g), "
             "no skid. Paper: A Virtual Driveline Concept to Maximize Mobility Performance of "
             "Autonomous Electric Vehicles.",
             veh.name, ter.name, cfg.distance_m, cfg.dx_m, sim.n_points, cfg.seed,
             veh.model.omega0_rad_s, V_a_star, n_wheels * veh.model.u_fd);
    join(path, sizeof path, out, "report.md");
    FILE *md = cli_open_output("report", path);
    char hpath[1200];
    join(hpath, sizeof hpath, out, "report.html");
    FILE *html = cli_open_output("report", hpath);
    if (!md || !html) {
        if (md)
            fclose(md);
        if (html)
            fclose(html);
        vds_sim_result_free(&sim);
        return VDS_EXIT_IO;
    }
    fprintf(md, "# vds report: the paper's study reproduced\n\n%s\n", intro);
    fprintf(html, "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
                  "<title>vds report</title>\n<style>body{font-family:sans-serif;max-width:1150px;"
                  "margin:2em auto;padding:0 1em;color:#222}table{border-collapse:collapse;margin:1em 0}"
                  "td,th{border:1px solid #bbb;padding:4px 10px;text-align:right}td:first-child,"
                  "th:first-child{text-align:left}th{background:#eee}.note{color:#555;font-size:90%%}"
                  "figure{margin:1.5em 0}svg{max-width:100%%;height:auto}figcaption{font-weight:bold}"
                  "</style></head><body>\n<h1>vds report: the paper's study reproduced</h1>\n<p>");
    html_escape(html, intro);
    fprintf(html, "</p>\n");

    fprintf(md, "\n## Mechanical driveline (Table 1 cases, Table 2)\n");
    fprintf(html, "<h2>Mechanical driveline (Table 1 cases, Table 2)</h2>\n");
    table_md(md, "Table 2 (Case III optimum, Brent's method)", t2, 6);
    table_html(html, "Table 2 (Case III optimum, Brent's method)", t2, 6);
    table_md(md, "Zero-force boundaries (Cases I and II, Brent's root finder)", zeros, 6);
    table_html(html, "Zero-force boundaries (Cases I and II, Brent's root finder)", zeros, 6);

    fprintf(md, "\n## The 1000 m course (Tables 3-4, Eq. 31)\n");
    fprintf(html, "<h2>The course (Tables 3-4, Eq. 31)</h2>\n");
    table_md(md, "Table 3: mean velocity-based mobility performance index", t3, 3);
    table_html(html, "Table 3: mean velocity-based mobility performance index", t3, 3);
    table_md(md, "Table 4: mean actual velocity", t4, 3);
    table_html(html, "Table 4: mean actual velocity", t4, 3);
    table_md(md, "Eq. (31): lateral effect of the left/right force difference", t31, 2);
    table_html(html, "Eq. (31): lateral effect of the left/right force difference", t31, 2);

    fprintf(md, "\n**All drivelines on the same terrain**\n\n| driveline | eta mean | eta std | eta min | eta max | V_x mean [m/s] | immobilized | slip loss [W] | tractive eff. | max dF_LR [N] | alpha_max [deg] |\n|---|---|---|---|---|---|---|---|---|---|---|\n");
    fprintf(html, "<h3>All drivelines on the same terrain</h3>\n<table><tr><th>driveline</th><th>eta mean</th><th>eta std</th><th>eta min</th><th>eta max</th><th>V_x mean [m/s]</th><th>immobilized</th><th>slip loss [W]</th><th>tractive eff.</th><th>max dF_LR [N]</th><th>alpha_max [deg]</th></tr>\n");
    for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
        const vds_sim_stats *s = &sim.stats[d];
        if (s->steps == 0)
            continue;
        char b[11][48];
        fmt(b[0], 48, s->eta_mean, 4); fmt(b[1], 48, s->eta_std, 4); fmt(b[2], 48, s->eta_min, 4);
        fmt(b[3], 48, s->eta_max, 4); fmt(b[4], 48, s->V_mean, 4);
        snprintf(b[5], 48, "%.2f %%", 100.0 * s->immobilized_fraction);
        fmt(b[6], 48, s->slip_power_loss_mean_W, 0); fmt(b[7], 48, s->tractive_efficiency_mean, 4);
        fmt(b[8], 48, s->dF_LR_max_all_N, 0); fmt(b[9], 48, s->alpha_max_deg, 3);
        fprintf(md, "| %s | %s | %s | %s | %s | %s | %s | %s | %s | %s | %s |\n", vds_driveline_name(d),
                b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7], b[8], b[9]);
        fprintf(html, "<tr><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td></tr>\n",
                vds_driveline_name(d), b[0], b[1], b[2], b[3], b[4], b[5], b[6], b[7], b[8], b[9]);
    }
    fprintf(html, "</table>\n");

    fprintf(md, "\n**The VDS under each normalization** (eta is unbounded under u -> c u; the paper "
                "does not state what it held fixed; docs/optimizer.md)\n\n| normalization | target | VDS eta mean | VDS V_x mean [m/s] | gain over open [%%] | max dF_LR [N] | alpha_max [deg] |\n|---|---|---|---|---|---|---|\n");
    fprintf(html, "<h3>The VDS under each normalization</h3>\n<p>eta is unbounded under u -&gt; c u; "
                  "the paper does not state what it held fixed (docs/optimizer.md). The last row "
                  "uses the ratio sum at which the VDS mean equals the paper's 1.0462.</p>\n<table><tr>"
                  "<th>normalization</th><th>target</th><th>VDS eta mean</th><th>VDS V_x mean [m/s]</th>"
                  "<th>gain over open [%%]</th><th>max dF_LR [N]</th><th>alpha_max [deg]</th></tr>\n");
    for (int k = 0; k < 4; ++k) {
        char b[7][48];
        if (isfinite(nrows[k].target))
            snprintf(b[0], 48, "%.4f", nrows[k].target);
        else
            snprintf(b[0], 48, "open-diff. power");
        fmt(b[1], 48, nrows[k].eta, 4); fmt(b[2], 48, nrows[k].V, 4); fmt(b[3], 48, nrows[k].gain, 2);
        fmt(b[4], 48, nrows[k].dF, 0); fmt(b[5], 48, nrows[k].alpha, 3);
        fprintf(md, "| %s | %s | %s | %s | %s | %s | %s |\n", nrows[k].name, b[0], b[1], b[2], b[3], b[4], b[5]);
        fprintf(html, "<tr><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td><td>%s</td></tr>\n",
                nrows[k].name, b[0], b[1], b[2], b[3], b[4], b[5]);
    }
    fprintf(html, "</table>\n");
    if (runs > 1) {
        fprintf(md, "\n**Monte Carlo** over seeds %lu..%lu (%ld runs): mean gain %+.3f %%, 95 %% "
                    "interval [%+.3f, %+.3f] %%; mean eta open %.4f, locked %.4f, VDS %.4f.\n",
                cfg.seed, cfg.seed + (unsigned long)runs - 1, runs, mc.gain_mean, mc.gain_ci95_lo,
                mc.gain_ci95_hi, mc.eta_mean[0], mc.eta_mean[1], mc.eta_mean[2]);
        fprintf(html, "<p><b>Monte Carlo</b> over seeds %lu..%lu (%ld runs): mean gain %+.3f %%, 95 %% "
                      "interval [%+.3f, %+.3f] %%; mean eta open %.4f, locked %.4f, VDS %.4f.</p>\n",
                cfg.seed, cfg.seed + (unsigned long)runs - 1, runs, mc.gain_mean, mc.gain_ci95_lo,
                mc.gain_ci95_hi, mc.eta_mean[0], mc.eta_mean[1], mc.eta_mean[2]);
    }

    fprintf(md, "\n## Figures\n");
    fprintf(html, "<h2>Figures</h2>\n");
    for (size_t k = 0; k < nfig; ++k) {
        char name[128], title[160];
        report_figure_info(k, name, sizeof name, title, sizeof title);
        if (figures_ok)
            fprintf(md, "\n### %s\n\n![%s](%s.png)\n\nData and script: `%s.gp` (SVG: `%s.svg`).\n",
                    title, title, name, name, name);
        else
            fprintf(md, "\n### %s\n\nNot drawn (gnuplot was not run); script: `%s.gp`.\n", title, name);
        fprintf(html, "<figure><figcaption>");
        html_escape(html, title);
        fprintf(html, "</figcaption>\n");
        char svg[1200];
        snprintf(svg, sizeof svg, "%s/%s.svg", out, name);
        if (!figures_ok || inline_svg(html, svg) != 0)
            fprintf(html, "<p>Not drawn (gnuplot was not run); script: %s.gp</p>\n", name);
        fprintf(html, "</figure>\n");
    }
    fprintf(md, "\n## Files\n\nCSV: `sweep-case-I.csv`, `sweep-case-II.csv`, `sweep-case-III.csv` "
                "(Figs. 2-6), `course-1s.csv` (the first second, every step), `course-all.csv` "
                "(the whole course, every %zu-th step), `monte-carlo-runs.csv`; `report.json` holds "
                "every number above, as `vds sweep --json` and `vds simulate --json` print them.\n",
            stride);
    fprintf(html, "</body></html>\n");
    vds_sim_result_free(&sim);
    code = cli_close_output("report", path, md);
    const int code2 = cli_close_output("report", hpath, html);
    if (code == VDS_EXIT_OK)
        code = code2;
    if (code == VDS_EXIT_OK && !quiet)
        printf("report written to %s/report.html and %s/report.md%s\n", out, out,
               figures_ok ? "" : " (without figures)");
    if (code == VDS_EXIT_OK && figures && !figures_ok)
        code = VDS_EXIT_IO;
    return code;
}
