/* vds simulate: the 1000 m course, open differentials against locked ratios and the VDS. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "cli_common.h"
#include "commands.h"
#include "escape.h"
#include "outputs.h"
#include "vds/fair.h"
#include "vds/paper_reference.h"
#include "vds/simulate.h"
#include "vds/warnings.h"

typedef struct {
    cli_vehicle_opt vehicle;
    cli_course_opt course;
    unsigned drivelines;
    int norm;
    double sum;
    int no_skid, json, quiet, compare_paper;
    const char *csv;
} simulate_args;

static const cli_choice driveline_choices[] = {
    {"open", VDS_DRIVELINE_OPEN, 0},
    {"locked", VDS_DRIVELINE_LOCKED, 0},
    {"equal-slip", VDS_DRIVELINE_EQUAL_SLIP, 0},
    {"vds", VDS_DRIVELINE_VDS, 0},
    {NULL, 0, 0},
};

static const cli_choice sim_norm_choices[] = {
    {"ratio-sum", VDS_NORM_RATIO_SUM, 0}, {"mean-speed", VDS_NORM_MEAN_SPEED, 0},
    {"power", VDS_NORM_POWER, 0},         {NULL, 0, 0},
};

static const cli_opt simulate_opts[] = {
    CLI_VEHICLE_OPTIONS(simulate_args, vehicle),
    CLI_COURSE_OPTIONS(simulate_args, course),
    {.name = "drivelines", .kind = CLI_CHOICES, .offset = offsetof(simulate_args, drivelines),
     .metavar = "LIST", .help = "the drivelines to compare (docs/simulation.md)",
     .choices = driveline_choices, .ival = 0, .deflt = "all four"},
    {.name = "norm", .kind = CLI_CHOICE, .offset = offsetof(simulate_args, norm), .metavar = "NAME",
     .help = "the budget of equal-slip and the VDS (what is held equal, see above)",
     .ival = VDS_NORM_POWER, .choices = sim_norm_choices},
    {.name = "sum", .kind = CLI_REAL, .offset = offsetof(simulate_args, sum), .metavar = "VALUE",
     .help = "ratio-sum U or mean-speed K (power always holds the reference driveline's power at "
             "each instant)", .dval = NAN, .deflt = "n u_fd or n / u_fd", .lo = 1e-6, .hi = 1e12},
    {.name = "allow-skid", .kind = CLI_CLEAR, .offset = offsetof(simulate_args, no_skid), .ival = 1,
     .help = "let the VDS skid wheels (exact global solve, ~0.05 ms per step at 4 wheels; at "
             "most 8 wheels)"},
    {.name = "runs", .kind = CLI_WHOLE, .offset = offsetof(simulate_args, course.runs),
     .metavar = "N", .help = "Monte Carlo over seeds S .. S+N-1", .dval = 1, .lo = 1, .hi = 100000},
    CLI_THREADS_OPTION(simulate_args, course),
    {.name = "csv", .kind = CLI_TEXT, .offset = offsetof(simulate_args, csv), .metavar = "FILE",
     .help = "one run: the series per step; several runs: one row per run (written whole or not "
             "at all)"},
    {.name = "json", .kind = CLI_SET, .offset = offsetof(simulate_args, json),
     .help = "print one JSON object (docs/json-output.md)"},
    {.name = "quiet", .kind = CLI_SET, .offset = offsetof(simulate_args, quiet),
     .help = "no progress on the terminal (there is none when stderr is not one)"},
    {.name = "compare-paper", .kind = CLI_SET, .offset = offsetof(simulate_args, compare_paper),
     .help = "quote the paper's Tables 3-4 for any vehicle (default: only for the paper's vehicle, "
             "the preset paper-4x4 or a file equal to it)"},
};

static const cli_exit_doc simulate_exits[] = {
    {0, cli_exit_ok},
    {1, cli_exit_usage},
    {2, cli_exit_input},
    {3, "a requested driveline cannot move anywhere on the course: immobilized, infeasible or "
        "motor-limited at every step (of every run); the results are printed"},
    {4, cli_exit_io},
    {5, cli_exit_numeric},
};

static const cli_command simulate_cmd = {
    "simulate",
    "Drives the vehicle over a stochastic course (quasi-static, stepping along distance; every\n"
    "driveline on the same terrain) and compares open differentials, locked ratios (u_fd), equal\n"
    "slip (every wheel at one slip) and the VDS optimizer: the paper's Figs. 8-13, Tables 3-4\n"
    "and Eq. (31), as printed and from the yaw moment of all axles. What is held equal: omega_0\n"
    "(the value that gives the vehicle's V_a*; eta = V_x / V_a*) for every driveline, and the\n"
    "budget of equal slip and the VDS (--norm):\n"
    "  power       equal wheel power: the open differentials' at each instant (the gain over\n"
    "              locked ratios from a second VDS run at the locked driveline's power); default\n"
    "  mean-speed  equal mean wheel speed, sum 1/u_i = K (default n / u_fd, the base drivelines')\n"
    "  ratio-sum   sum u_i = U (default n u_fd): the paper's Case III reading; the mean wheel\n"
    "              speed may rise\n"
    "It prints the VDS's gain over open differentials, locked ratios and equal slip, and how\n"
    "much of the course each driveline could not move (immobilized, infeasible, motor-limited:\n"
    "motor limits apply to every driveline, docs/simulation.md). Warnings go to stderr.\n",
    simulate_opts, CLI_COUNT(simulate_opts), simulate_exits, CLI_COUNT(simulate_exits)};

static void print_stats(cli_out *o, const vds_sim_result *r)
{
    cli_out_printf(o, "%-17s %8s %8s %8s %8s %9s %7s %7s %7s %9s %6s %9s %9s %9s\n", "driveline",
                   "eta mean", "eta std", "eta min", "eta max", "V_x [m/s]", "immob.", "infeas.",
                   "motor", "loss [W]", "loss %", "dF_LR [N]", "a31 [deg]", "ayaw [deg]");
    for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
        const vds_sim_stats *s = &r->stats[d];
        if (s->steps == 0)
            continue;
        const double share = 100.0 * s->slip_power_loss_mean_W / s->power_mean_W;
        cli_out_printf(o, "%-17s %8s %8s %8s %8s %9s %7s %7s %7s %9s %6s %9s %9s %9s\n",
                       vds_driveline_name(d), cli_fixed(s->eta_mean, 4).s,
                       cli_fixed(s->eta_std, 4).s, cli_fixed(s->eta_min, 4).s,
                       cli_fixed(s->eta_max, 4).s, cli_fixed(s->V_mean, 4).s,
                       cli_fixed(s->immobilized_fraction, 4).s,
                       cli_fixed(s->infeasible_fraction, 4).s,
                       cli_fixed(s->motor_limited_fraction, 4).s,
                       cli_fixed(s->slip_power_loss_mean_W, 0).s, cli_fixed(share, 1).s,
                       cli_fixed(s->dF_LR_max_all_N, 0).s, cli_fixed(s->alpha_max_deg, 4).s,
                       cli_fixed(s->alpha_yaw_deg, 4).s);
    }
    cli_out_puts(o, "(immob., infeas., motor: the shares of the steps where the driveline cannot move "
                    "because traction cannot carry F_sum, no ratios meet the budget, or the motors "
                    "cannot deliver; loss: slip power loss, also as a share of the wheel power; "
                    "a31: Eq. (31) as printed, ayaw: from the yaw moment of all axles)\n");
}

/* Plain sentences for every driveline that cannot move somewhere. */
static void print_not_moving(cli_out *o, const vds_sim_result *r)
{
    int any = 0;
    for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
        const vds_sim_stats *s = &r->stats[d];
        if (s->steps == 0 || s->mobile == s->steps)
            continue;
        const double f[3] = {s->immobilized_fraction, s->infeasible_fraction,
                             s->motor_limited_fraction};
        static const char *const why[3] = {
            "immobilized (traction cannot carry F_sum)", "infeasible (no ratios meet the budget)",
            "motor-limited (the motors' torque, speed or power limits prevent motion)"};
        cli_out_printf(o, "%s%s cannot move at %s %% of the steps:", any ? "" : "\n",
                       vds_driveline_label(d),
                       cli_fixed(100.0 * (1.0 - (double)s->mobile / (double)s->steps), 2).s);
        const char *sep = " ";
        for (int k = 0; k < 3; ++k)
            if (f[k] > 0.0) {
                cli_out_printf(o, "%s%s %% %s", sep, cli_fixed(100.0 * f[k], 2).s, why[k]);
                sep = ", ";
            }
        cli_out_putc(o, '\n');
        any = 1;
    }
}

/* The VDS's largest left/right force difference per axle (Eq. 31's input), labelled. */
static void print_axles(cli_out *o, const vds_vehicle_spec *veh, const vds_sim_result *r)
{
    const vds_sim_stats *s = &r->stats[VDS_DRIVELINE_VDS];
    int pairs = 0;
    for (int a = 1; a <= r->n_axles; ++a)
        pairs += out_axle_has_pair(veh, a);
    if (s->steps == 0 || s->mobile == 0 || !pairs)
        return; /* no VDS, or axle-equivalent wheels: no left and right */
    cli_out_puts(o, "\nVDS's largest |F_right - F_left| per axle:");
    for (int a = 0; a < r->n_axles && a < VDS_SIM_MAX_AXLES; ++a) {
        char label[32];
        const int pair = out_axle_has_pair(veh, a + 1);
        cli_out_printf(o, "%s %s %s%s", a ? "," : "", out_axle_label(a + 1, r->n_axles, label,
                                                                     sizeof label),
                       pair ? cli_fixed(s->dF_LR_max_N[a], 0).s : "n/a", pair ? " N" : "");
    }
    cli_out_printf(o, "; largest yaw moment of all axles %s N m\n",
                   cli_fixed(s->yaw_moment_max_N_m, 0).s);
}

static void print_gains(cli_out *o, const vds_vehicle_spec *veh, const vds_sim_result *r)
{
    static const int bases[3] = {VDS_DRIVELINE_OPEN, VDS_DRIVELINE_LOCKED,
                                 VDS_DRIVELINE_EQUAL_SLIP};
    static const char *const words[3] = {"over open differentials", "over locked ratios",
                                         "over equal slip"};
    int header = 0;
    for (int k = 0; k < 3; ++k) {
        const vds_sim_gain *g = out_gain(r, bases[k]);
        if (g->steps == 0)
            continue;
        if (!header)
            cli_out_puts(o, "\nThe VDS's gain (means over the steps where both move):\n");
        header = 1;
        char held[320];
        cli_out_printf(o, "  gain %-24s %s %%   eta %s vs %s, V_x %s %%, %zu steps\n"
                          "       held equal: %s\n",
                       words[k], cli_signed(g->gain_percent, 2).s, cli_fixed(g->eta, 4).s,
                       cli_fixed(g->eta_base, 4).s, cli_signed(g->gain_V_percent, 2).s, g->steps,
                       out_held_equal(r, veh, bases[k], held, sizeof held));
    }
}

static void print_text(cli_out *o, const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                       const vds_sim_result *r, const vds_mc_summary *mc, int paper)
{
    const vds_sim_config *c = &r->config;
    const double V_a_star = veh->model.omega0_rad_s * vds_rolling_radius_base(&veh->model);
    cli_out_printf(o, "vehicle %s on terrain %s: %s m in steps of %s m (%zu steps), seed %lu%s\n",
                   cli_text(veh->name).s, cli_text(ter->name).s, cli_general(c->distance_m, 6).s,
                   cli_general(c->dx_m, 6).s, r->n_points, c->seed, mc ? " (first run)" : "");
    cli_out_printf(o, "budget of equal-slip and the VDS: %s%s, %s; omega_0 = %s rad/s for every "
                      "driveline (V_a* = %s m/s)\n\n",
                   vds_normalization_name(c->norm),
                   c->norm == VDS_NORM_POWER ? " (equal power)"
                   : c->norm == VDS_NORM_MEAN_SPEED ? " (equal mean wheel speed)"
                                                    : " (the paper's Case III reading)",
                   c->no_skid ? "no skid" : "skid allowed", cli_fixed(veh->model.omega0_rad_s, 4).s,
                   cli_fixed(V_a_star, 4).s);
    print_stats(o, r);
    print_not_moving(o, r);
    print_axles(o, veh, r);
    print_gains(o, veh, r);
    if (paper && r->over_open.steps > 0)
        cli_out_printf(o, "  (paper, Tables 3-4: VDS %s vs open %s, %s %%; its budget is not stated: "
                          "vds report explains the difference)\n",
                       cli_fixed(vds_paper(VDS_PAPER_T3_ETA_VDS), 4).s,
                       cli_fixed(vds_paper(VDS_PAPER_T3_ETA_OPEN), 4).s,
                       cli_signed(vds_paper(VDS_PAPER_T3_GAIN), 2).s);
    if (!mc)
        return;
    const vds_mc_interval *iv[3] = {&mc->gain_over_open, &mc->gain_over_locked,
                                    &mc->gain_over_equal_slip};
    static const char *const words[3] = {"over open differentials", "over locked ratios",
                                         "over equal slip"};
    cli_out_printf(o, "\nMonte Carlo, %zu runs (seeds %lu..%lu), mean gain and 95 %% interval:\n",
                   mc->runs, c->seed, c->seed + (unsigned long)mc->runs - 1);
    for (int k = 0; k < 3; ++k)
        if (iv[k]->n > 0)
            cli_out_printf(o, "  gain %-24s %s %%   [%s, %s] %% (%zu runs)\n", words[k],
                           cli_signed(iv[k]->mean, 3).s, cli_signed(iv[k]->ci95_lo, 3).s,
                           cli_signed(iv[k]->ci95_hi, 3).s, iv[k]->n);
        else
            cli_out_printf(o, "  gain %-24s n/a (a driveline was not simulated or never moved)\n",
                           words[k]);
}

/* The checks of the options that need each other or the vehicle. Returns an exit code. */
static int check(const simulate_args *a, const vds_vehicle_spec *veh)
{
    if (cli_check_last_seed("simulate", a->course.seed, a->course.runs) != VDS_EXIT_OK)
        return VDS_EXIT_USAGE;
    if (!isnan(a->sum) && a->norm == VDS_NORM_POWER) {
        fprintf(stderr, "vds simulate: option --sum: the power normalization uses the open "
                        "driveline's power at each instant; --sum is for ratio-sum and mean-speed\n");
        return VDS_EXIT_USAGE;
    }
    if (!a->no_skid && veh->model.n > 8) {
        fprintf(stderr, "vds simulate: --allow-skid supports at most 8 wheels (the vehicle has %zu)\n",
                veh->model.n);
        return VDS_EXIT_USAGE;
    }
    return VDS_EXIT_OK;
}

/* Exit code 3 with a message for each requested driveline that cannot move at all (in every
 * run), else 0. */
static int stuck_drivelines(const vds_sim_result *runs, size_t n)
{
    int code = VDS_EXIT_OK;
    for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
        if (!((runs[0].config.drivelines >> d) & 1u))
            continue;
        size_t stuck = 0;
        for (size_t k = 0; k < n; ++k)
            stuck += (size_t)out_driveline_stuck(&runs[k], d);
        if (stuck == n) {
            const vds_sim_stats *s = &runs[0].stats[d];
            fprintf(stderr, "vds simulate: the %s driveline cannot move on this course%s: at none "
                            "of its %zu steps (immobilized %s, infeasible %s, motor-limited %s)\n",
                    vds_driveline_name(d), n > 1 ? " in any run" : "", runs[0].n_points,
                    cli_fixed(s->immobilized_fraction, 4).s, cli_fixed(s->infeasible_fraction, 4).s,
                    cli_fixed(s->motor_limited_fraction, 4).s);
            code = VDS_EXIT_PHYSICS;
        }
    }
    return code;
}

/* Runs the course(s) and writes the CSV; *first is the first run, *all the runs (NULL for
 * one). Returns an exit code. */
static int run(const simulate_args *a, const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
               vds_sim_config *cfg, vds_sim_result *first, vds_sim_result **all, vds_mc_summary *mc)
{
    const long runs = a->course.runs;
    *all = NULL;
    if (runs == 1) {
        cfg->keep_series = a->csv != NULL;
        const vds_status st = vds_simulate(veh, ter, cfg, first);
        if (st != VDS_OK) {
            fprintf(stderr, "vds simulate: %s\n", vds_status_message(st));
            return cli_exit_for_status(st);
        }
        const int code = a->csv ? out_series_csv("simulate", a->csv, veh, first, 0, first->n_points, 1)
                                : VDS_EXIT_OK;
        if (code != VDS_EXIT_OK)
            vds_sim_result_free(first);
        return code;
    }
    out_progress prog = out_progress_start("simulate: Monte Carlo", a->quiet);
    *all = calloc((size_t)runs, sizeof **all);
    const vds_status st = *all ? vds_monte_carlo(veh, ter, cfg, (size_t)runs, (int)a->course.threads,
                                                 *all, mc, out_progress_fn(&prog), &prog)
                               : VDS_ERR_NOMEM;
    if (st != VDS_OK) {
        free(*all);
        *all = NULL;
        fprintf(stderr, "vds simulate: %s\n", vds_status_message(st));
        return cli_exit_for_status(st);
    }
    out_progress_end(&prog);
    *first = (*all)[0];
    const int code = a->csv ? out_runs_csv("simulate", a->csv, *all, (size_t)runs) : VDS_EXIT_OK;
    if (code != VDS_EXIT_OK) {
        free(*all);
        *all = NULL;
    }
    return code;
}

int cmd_simulate(cli_out *so, int argc, char **argv)
{
    simulate_args a;
    const int parsed = cli_parse(&simulate_cmd, so, argc, argv, &a);
    if (parsed != CLI_PARSED)
        return parsed == CLI_HELP ? VDS_EXIT_OK : VDS_EXIT_USAGE;
    vds_sim_config cfg = vds_sim_config_default();
    cli_course_to_config(&a.course, &cfg);
    if (a.drivelines)
        cfg.drivelines = a.drivelines;
    cfg.norm = (vds_normalization)a.norm;
    cfg.norm_target = a.sum;
    cfg.no_skid = a.no_skid;
    vds_vehicle_spec veh;
    vds_terrain_spec ter;
    int code = cli_load_vehicle("simulate", &a.vehicle, &veh);
    if (code != VDS_EXIT_OK || (code = check(&a, &veh)) != VDS_EXIT_OK ||
        (code = cli_load_course("simulate", &a.course, &veh, &ter)) != VDS_EXIT_OK)
        return code;
    gsl_set_error_handler_off();
    vds_sim_result first, *all = NULL;
    vds_mc_summary mc;
    if ((code = run(&a, &veh, &ter, &cfg, &first, &all, &mc)) != VDS_EXIT_OK)
        return code;
    const vds_mc_summary *m = all ? &mc : NULL;
    vds_warnings warn;
    vds_warnings_init(&warn);
    vds_check_vehicle(&veh, NAN, &warn);
    vds_check_simulation(&veh, &first, &warn);
    const int paper = a.compare_paper || vds_is_paper_vehicle(&veh);
    if (a.json)
        code = cli_print_json("simulate", so, out_sim_json(&veh, &ter, &first, m, &warn));
    else
        print_text(so, &veh, &ter, &first, m, paper);
    out_warnings_print("simulate", &warn);
    const int stuck = all ? stuck_drivelines(all, (size_t)a.course.runs) : stuck_drivelines(&first, 1);
    if (all)
        free(all);
    else
        vds_sim_result_free(&first);
    return code != VDS_EXIT_OK ? code : stuck;
}
