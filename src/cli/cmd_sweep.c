/* vds sweep: the paper's Table 1 cases, the data of Figs. 2-6 and the Table 2 row. */
#include <gsl/gsl_errno.h>
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "cli_common.h"
#include "commands.h"
#include "escape.h"
#include "outputs.h"
#include "vds/study.h"
#include "vds/sweep.h"
#include "vds/warnings.h"

typedef struct {
    cli_vehicle_opt vehicle;
    int which;
    long points;
    const char *axles;
    const char *csv;
    int json;
} sweep_args;

static const cli_choice case_choices[] = {
    {"I", VDS_CASE_I, 0},  {"II", VDS_CASE_II, 0}, {"III", VDS_CASE_III, 0},
    {"1", VDS_CASE_I, 1},  {"2", VDS_CASE_II, 1},  {"3", VDS_CASE_III, 1},
    {NULL, 0, 0},
};

static const cli_opt sweep_opts[] = {
    CLI_VEHICLE_OPTIONS(sweep_args, vehicle),
    {.name = "case", .kind = CLI_CHOICE, .offset = offsetof(sweep_args, which), .metavar = "C",
     .help = "the case of Table 1", .ival = -1, .choices = case_choices, .flags = CLI_REQUIRED},
    {.name = "points", .kind = CLI_WHOLE, .offset = offsetof(sweep_args, points), .metavar = "N",
     .help = "grid points", .dval = 381, .deflt = "381 (step 0.005 u_fd)", .lo = 3, .hi = 1000000},
    {.name = "axles", .kind = CLI_TEXT, .offset = offsetof(sweep_args, axles), .metavar = "GROUPS",
     .help = "which axles get u1 and which u2, e.g. 1,2:3,4; the others keep u_fd (the output "
             "names them)", .sval = "1:2",
     .allowed = "two groups A[,A...]:B[,B...] of the vehicle's axle numbers, no axle in both"},
    {.name = "csv", .kind = CLI_TEXT, .offset = offsetof(sweep_args, csv), .metavar = "FILE",
     .help = "write the sweep data as CSV (written whole or not at all)"},
    {.name = "json", .kind = CLI_SET, .offset = offsetof(sweep_args, json),
     .help = "print one JSON object (docs/json-output.md)"},
};

static const cli_exit_doc sweep_exits[] = {
    {0, cli_exit_ok},
    {1, cli_exit_usage},
    {2, cli_exit_input},
    {3, "the vehicle cannot move at any point of the sweep"},
    {4, cli_exit_io},
    {5, cli_exit_numeric},
};

static const cli_command sweep_cmd = {
    "sweep",
    "Sweeps two gear ratios as in the paper's Table 1: u1 for the wheels of the first group of\n"
    "axles (--axles, default axle 1), u2 for the second (default axle 2); wheels on other axles\n"
    "keep u_fd:\n"
    "  I    u1 from 0.1 u_fd to 2 u_fd, u2 = u_fd\n"
    "  II   u1 = u_fd, u2 from 0.1 u_fd to 2 u_fd\n"
    "  III  u1 from 0.1 u_fd to 2 u_fd, u2 = 2.1 u_fd - u1\n"
    "Writes the data of Figs. 2-6 (u, m_H, s, F of every axle, eta_vmp, s_dv against the swept\n"
    "ratio) and prints the maximum of eta_vmp along the sweep (Table 2 for Case III; Brent's\n"
    "method, not read off the grid; s1, s2 are the groups' mean slips) and the ratios where a\n"
    "group's force is zero (Brent's root finder).\n",
    sweep_opts, CLI_COUNT(sweep_opts), sweep_exits, CLI_COUNT(sweep_exits)};

static void print_text(cli_out *o, const vds_vehicle_spec *spec, const vds_study_sweep *s)
{
    const vds_sweep_case which = s->sweep.which;
    const vds_sweep_optimum *opt = &s->optimum;
    const char *swept = which == VDS_CASE_II ? "u2" : "u1";
    char g1[96], g2[96], held[96];
    out_axles_text(s->sweep.group[0], g1, sizeof g1);
    out_axles_text(s->sweep.group[1], g2, sizeof g2);
    out_axles_text(s->held, held, sizeof held);
    cli_out_printf(o, "Case %s on vehicle %s: %s from %s to %s, %d points%s\n",
                   out_case_name(which), cli_text(spec->name).s, swept, cli_fixed(s->sweep.p_min, 4).s,
                   cli_fixed(s->sweep.p_max, 4).s, s->points,
                   which == VDS_CASE_III ? " (u1 + u2 = 2.1 u_fd)" : "");
    cli_out_printf(o, "u1: %s; u2: %s; held at u_fd: %s\n", g1, g2, held);
    if (opt->status == VDS_OK) {
        cli_out_printf(o, "maximum of eta_vmp%s:\n", opt->at_bound ? " (at an end of the range)" : "");
        cli_out_printf(o, "  eta_vmp %s  s_dv %s  u1 %s  u2 %s  s1 %s  s2 %s\n",
                       cli_fixed(opt->eta_vmp, 6).s, cli_fixed(opt->s_dv, 6).s,
                       cli_fixed(opt->u1, 6).s, cli_fixed(opt->u2, 6).s, cli_fixed(opt->s1, 6).s,
                       cli_fixed(opt->s2, 6).s);
    } else {
        cli_out_printf(o, "no mobile point on the sweep: %s\n", vds_status_message(opt->status));
    }
    cli_out_printf(o, "zero circumferential force:%s\n", s->n_zero ? "" : " none in the range");
    for (int i = 0; i < s->n_zero; ++i)
        cli_out_printf(o, "  the u%d group (%s) at %s = %s (u1 %s, u2 %s)\n", s->zero[i].group,
                       s->zero[i].group == 1 ? g1 : g2, swept, cli_fixed(s->zero[i].p, 6).s,
                       cli_fixed(s->zero[i].u1, 6).s, cli_fixed(s->zero[i].u2, 6).s);
}

int cmd_sweep(cli_out *so, int argc, char **argv)
{
    sweep_args a;
    const int parsed = cli_parse(&sweep_cmd, so, argc, argv, &a);
    if (parsed != CLI_PARSED)
        return parsed == CLI_HELP ? VDS_EXIT_OK : VDS_EXIT_USAGE;
    vds_vehicle_spec spec;
    int code = cli_load_vehicle("sweep", &a.vehicle, &spec);
    if (code != VDS_EXIT_OK)
        return code;
    vds_sweep def = vds_sweep_paper(&spec, (vds_sweep_case)a.which);
    char err[256];
    if (vds_sweep_parse_groups(a.axles, spec.geometry.n_axles, def.group, err, sizeof err) != 0) {
        fprintf(stderr, "vds sweep: option --axles: %s: %s; allowed: two groups A[,A...]:B[,B...] "
                        "of axle numbers 1 to %d (e.g. 1:2, 1,2:3,4), no axle in both\n",
                out_quote(a.axles).s, err, spec.geometry.n_axles);
        return VDS_EXIT_USAGE;
    }
    if (vds_sweep_check_groups(&spec, &def) != 0) {
        fprintf(stderr, "vds sweep: option --axles: %s: every axle of a group needs a wheel of the "
                        "vehicle (field wheels[].axle)\n", out_quote(a.axles).s);
        return VDS_EXIT_USAGE;
    }
    gsl_set_error_handler_off();
    vds_study_sweep sw;
    const vds_status st = vds_study_sweep_run_with(&spec, &def, (int)a.points, 1e-10, &sw);
    if (st != VDS_OK) {
        fprintf(stderr, "vds sweep: %s\n", vds_status_message(st));
        return cli_exit_for_status(st);
    }
    if (a.csv && (code = out_sweep_csv("sweep", a.csv, &sw)) != VDS_EXIT_OK) {
        vds_study_sweep_free(&sw);
        return code;
    }
    vds_warnings w;
    vds_warnings_init(&w);
    vds_check_vehicle(&spec, NAN, &w);
    if (a.json) {
        cJSON *o = out_sweep_json(&spec, &sw);
        if (a.csv)
            cJSON_AddStringToObject(o, "csv", a.csv);
        out_warnings_json(o, &w);
        code = cli_print_json("sweep", so, o);
    } else {
        print_text(so, &spec, &sw);
        if (a.csv)
            cli_out_printf(so, "data written to %s\n", a.csv);
    }
    const vds_status opt = sw.optimum.status;
    vds_study_sweep_free(&sw);
    out_warnings_print("sweep", &w);
    if (code != VDS_EXIT_OK)
        return code;
    if (opt != VDS_OK)
        fprintf(stderr, "vds sweep: %s\n", vds_status_message(opt));
    return opt == VDS_OK ? VDS_EXIT_OK : cli_exit_for_status(opt);
}
