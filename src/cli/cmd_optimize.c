/* vds optimize: optimal virtual gear ratios for the vehicle's current conditions. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "cli_common.h"
#include "commands.h"
#include "escape.h"
#include "outputs.h"
#include "vds/fair.h"
#include "vds/optimize.h"
#include "vds/warnings.h"

typedef struct {
    cli_vehicle_opt vehicle;
    cli_override_opt over;
    int norm;
    double sum, u_min, u_max;
    int no_skid;
    int json;
} optimize_args;

static const cli_choice norm_choices[] = {
    {"ratio-sum", VDS_NORM_RATIO_SUM, 0}, {"mean-speed", VDS_NORM_MEAN_SPEED, 0},
    {"power", VDS_NORM_POWER, 0},         {"none", VDS_NORM_NONE, 0},
    {NULL, 0, 0},
};

static const cli_opt optimize_opts[] = {
    CLI_VEHICLE_OPTIONS(optimize_args, vehicle),
    CLI_OVERRIDE_OPTIONS(optimize_args, over),
    {.name = "norm", .kind = CLI_CHOICE, .offset = offsetof(optimize_args, norm), .metavar = "NAME",
     .help = "normalization (see above)", .ival = VDS_NORM_POWER, .choices = norm_choices},
    {.name = "sum", .kind = CLI_REAL, .offset = offsetof(optimize_args, sum), .metavar = "VALUE",
     .help = "the normalization's target: U, K or P [W] (see above)", .dval = NAN,
     .deflt = "as above", .lo = 1e-6, .hi = 1e12},
    {.name = "u-min", .kind = CLI_REAL, .offset = offsetof(optimize_args, u_min), .metavar = "U",
     .help = "lower ratio bound for every wheel", .dval = NAN, .deflt = "0.1 u_fd", .lo = 0.0,
     .hi = 1e6},
    {.name = "u-max", .kind = CLI_REAL, .offset = offsetof(optimize_args, u_max), .metavar = "U",
     .help = "upper ratio bound for every wheel", .dval = NAN, .deflt = "2 u_fd", .lo = 1e-6,
     .hi = 1e6},
    {.name = "no-skid", .kind = CLI_SET, .offset = offsetof(optimize_args, no_skid), .ival = 1,
     .help = "every F_i >= 0 (the default; exact optimum)", .group = "skid"},
    {.name = "allow-skid", .kind = CLI_CLEAR, .offset = offsetof(optimize_args, no_skid), .ival = 1,
     .help = "wheels may skid (F_i < 0): non-convex, solved globally (exact, slower: 0.1-15 ms; "
             "needs a finite --u-max; at most 8 wheels), see docs/optimizer.md",
     .group = "skid"},
    {.name = "json", .kind = CLI_SET, .offset = offsetof(optimize_args, json),
     .help = "print one JSON object (docs/json-output.md)"},
};

static const cli_exit_doc optimize_exits[] = {
    {0, cli_exit_ok},
    {1, cli_exit_usage},
    {2, cli_exit_input},
    {3, "immobilized (F_sum above what the wheels or motors can give) or infeasible (no ratios "
        "meet the normalization and constraints)"},
    {4, cli_exit_io},
    {5, "a solver did not converge, or the global search of --allow-skid reached its work "
        "budget (the best point found is printed; please report it)"},
};

static const cli_command optimize_cmd = {
    "optimize",
    "Finds the virtual gear ratios u_i (Eq. 23) that maximize eta_vmp (Eq. 30). eta is\n"
    "unbounded under u -> c u, so the problem is normalized (docs/optimizer.md), which says\n"
    "what is held equal against the base drivelines:\n"
    "  power       sum T_i omega_i = P    default P = the open-differential wheel power [W]\n"
    "                                     (the default: equal power)\n"
    "  mean-speed  sum 1/u_i = K          default K = n / u_fd (equal mean wheel speed)\n"
    "  ratio-sum   sum u_i = U            default U = n u_fd (the paper's Case III reading;\n"
    "                                     the mean wheel speed may rise)\n"
    "  none        bounds only (eta then measures the bounds; a warning says so)\n"
    "Constraints: u_min <= u_i <= u_max (default 0.1 u_fd .. 2 u_fd), no skid F_i >= 0\n"
    "(default), and the motor limits of the vehicle file (T_max_N_m, omega_max_rad_s, P_max_W).\n"
    "--mu, --radius, --F-sum and --grade change the conditions. Warnings go to stderr.\n",
    optimize_opts, CLI_COUNT(optimize_opts), optimize_exits, CLI_COUNT(optimize_exits)};

static double target_of(const vds_opt_problem *p)
{
    switch (p->norm) {
    case VDS_NORM_RATIO_SUM: return p->ratio_sum;
    case VDS_NORM_MEAN_SPEED: return p->inv_ratio_sum;
    case VDS_NORM_POWER: return p->power_W;
    case VDS_NORM_NONE: break;
    }
    return NAN;
}

static cJSON *result_json(const vds_vehicle_spec *spec, const vds_opt_problem *p,
                          const vds_opt_result *r, double grade, const vds_warnings *w)
{
    const int ok = r->status == VDS_OK;
    cJSON *o = out_json_object();
    cJSON_AddStringToObject(o, "status", vds_status_word(r->status));
    cJSON_AddStringToObject(o, "vehicle", spec->name);
    cJSON_AddStringToObject(o, "normalization", vds_normalization_name(p->norm));
    cli_json_number(o, "normalization_target", target_of(p));
    char held[320];
    cJSON_AddStringToObject(o, "held_equal",
                            vds_fair_held_equal(p->norm, target_of(p), VDS_DRIVELINE_OPEN,
                                                spec->model.n, spec->model.u_fd, held, sizeof held));
    cJSON_AddBoolToObject(o, "no_skid", p->no_skid);
    cli_json_number(o, "omega_0_rad_s", spec->model.omega0_rad_s);
    cli_json_number(o, "F_sum_N", spec->model.F_sum_N);
    cli_json_number(o, "grade_deg", grade);
    cli_json_number(o, "eta_vmp", ok ? r->state.eta_vmp : NAN);
    cli_json_number(o, "V_x_m_s", ok ? r->state.V_x_m_s : NAN);
    cli_json_number(o, "V_a_star_m_s", spec->model.omega0_rad_s * vds_rolling_radius_base(&spec->model));
    cli_json_number(o, "s_da", ok ? r->state.s_da : NAN);
    cli_json_number(o, "s_dv", ok ? r->state.s_dv : NAN);
    cJSON_AddBoolToObject(o, "speed_bounded", ok && r->speed_bounded);
    cli_json_number(o, "budget_used", ok && p->norm != VDS_NORM_NONE ? r->budget_used : NAN);
    cJSON *act = cJSON_AddArrayToObject(o, "active_constraints");
    cJSON *wheels = cJSON_AddArrayToObject(o, "wheels");
    for (size_t i = 0; ok && i < r->state.n; ++i) {
        for (unsigned bit = 1; bit <= VDS_ACTIVE_P_MAX; bit <<= 1)
            if (r->active[i] & bit) {
                cJSON *a = cJSON_CreateObject();
                cJSON_AddStringToObject(a, "wheel", spec->info[i].name);
                cJSON_AddStringToObject(a, "constraint", vds_active_name(bit));
                cJSON_AddItemToArray(act, a);
            }
        cJSON *x = cJSON_CreateObject();
        cJSON_AddStringToObject(x, "name", spec->info[i].name);
        cli_json_number(x, "u", r->state.u[i]);
        cli_json_number(x, "omega_rad_s", r->state.omega_rad_s[i]);
        cli_json_number(x, "torque_N_m", r->state.torque_N_m[i]);
        cli_json_number(x, "power_W", r->state.power_W[i]);
        cli_json_number(x, "s", r->state.s[i]);
        cli_json_number(x, "F_x_N", r->state.F_x_N[i]);
        cli_json_number(x, "m_H", r->state.m_H[i]);
        cJSON_AddItemToArray(wheels, x);
    }
    out_warnings_json(o, w);
    return o;
}

static void print_text(cli_out *o, const vds_vehicle_spec *spec, const vds_opt_problem *p,
                       const vds_opt_result *r)
{
    cli_out_printf(o, "vehicle %s, %zu driven wheels, normalization %s", cli_text(spec->name).s,
                   spec->model.n,
                   vds_normalization_name(p->norm));
    if (p->norm != VDS_NORM_NONE)
        cli_out_printf(o, " = %s", cli_general(target_of(p), 6).s);
    cli_out_printf(o, ", %s\n", p->no_skid ? "no skid" : "skid allowed");
    char held[320];
    cli_out_printf(o, "held equal: %s\n", vds_fair_held_equal(p->norm, target_of(p),
                   VDS_DRIVELINE_OPEN, spec->model.n, spec->model.u_fd, held, sizeof held));
    cli_out_printf(o, "status   %s\n", vds_status_word(r->status));
    if (r->status != VDS_OK)
        return;
    cli_out_printf(o, "eta_vmp  %s   V_x %s m/s   s_da %s\n", cli_fixed(r->state.eta_vmp, 6).s,
                   cli_fixed(r->state.V_x_m_s, 6).s, cli_fixed(r->state.s_da, 6).s);
    cli_out_printf(o, "\n%-8s %9s %11s %11s %11s %9s %11s  %s\n", "wheel", "u", "omega",
                   "T [N m]", "P [W]", "s", "F_x [N]", "active");
    for (size_t i = 0; i < r->state.n; ++i) {
        char act[96] = "";
        for (unsigned bit = 1; bit <= VDS_ACTIVE_P_MAX; bit <<= 1)
            if (r->active[i] & bit) {
                if (act[0])
                    strncat(act, ",", sizeof act - strlen(act) - 1);
                strncat(act, vds_active_name(bit), sizeof act - strlen(act) - 1);
            }
        const vds_state *st = &r->state;
        cli_out_printf(o, "%-8s %9s %11s %11s %11s %9s %11s  %s\n", cli_text(spec->info[i].name).s,
                       cli_fixed(st->u[i], 5).s, cli_fixed(st->omega_rad_s[i], 5).s,
                       cli_fixed(st->torque_N_m[i], 3).s, cli_fixed(st->power_W[i], 2).s,
                       cli_fixed(st->s[i], 6).s, cli_fixed(st->F_x_N[i], 3).s, act[0] ? act : "-");
    }
}

/* The problem of the command line: the vehicle's defaults, its motor limits, the bounds and
 * target given. Returns an exit code. */
static int set_up(const optimize_args *a, const vds_vehicle_spec *spec, cli_out *so,
                  vds_opt_problem *p)
{
    const size_t n = spec->model.n;
    const vds_normalization norm = (vds_normalization)a->norm;
    vds_opt_problem_default(&spec->model, norm, p);
    p->no_skid = a->no_skid;
    for (size_t i = 0; i < n; ++i) {
        p->T_max_N_m[i] = spec->info[i].T_max_N_m;
        p->omega_max_rad_s[i] = spec->info[i].omega_max_rad_s;
        p->P_max_W[i] = spec->info[i].P_max_W;
        if (!isnan(a->u_min))
            p->u_min[i] = a->u_min;
        if (!isnan(a->u_max))
            p->u_max[i] = a->u_max;
    }
    if (p->u_max[0] <= p->u_min[0]) {
        fprintf(stderr, "vds optimize: --u-max %.10g must be above --u-min %.10g\n", p->u_max[0],
                p->u_min[0]);
        return VDS_EXIT_USAGE;
    }
    if (!isnan(a->sum)) {
        if (norm == VDS_NORM_NONE) {
            fprintf(stderr, "vds optimize: option --sum has no meaning with --norm none; allowed "
                            "with ratio-sum, mean-speed, power\n");
            return VDS_EXIT_USAGE;
        }
        if (norm == VDS_NORM_RATIO_SUM)
            p->ratio_sum = a->sum;
        else if (norm == VDS_NORM_MEAN_SPEED)
            p->inv_ratio_sum = a->sum;
        else
            p->power_W = a->sum;
    }
    if (norm == VDS_NORM_POWER && isnan(a->sum)) {
        /* the open differentials' power: 0 W without load is a budget, a driveline that
         * cannot move is none (its state said, not "immobilized" for every case) */
        const int code = cli_power_reference("optimize", so, a->json, spec, "give --sum P",
                                             &p->power_W);
        if (code != VDS_EXIT_OK)
            return code;
    }
    if (!p->no_skid && n > 8) {
        fprintf(stderr, "vds optimize: --allow-skid supports at most 8 wheels (the vehicle has %zu)\n", n);
        return VDS_EXIT_USAGE;
    }
    return VDS_EXIT_OK;
}

int cmd_optimize(cli_out *so, int argc, char **argv)
{
    optimize_args a;
    const int parsed = cli_parse(&optimize_cmd, so, argc, argv, &a);
    if (parsed != CLI_PARSED)
        return parsed == CLI_HELP ? VDS_EXIT_OK : VDS_EXIT_USAGE;
    vds_vehicle_spec spec;
    double grade = NAN;
    int code = cli_load_vehicle("optimize", &a.vehicle, &spec);
    if (code != VDS_EXIT_OK ||
        (code = cli_apply_overrides("optimize", &optimize_cmd, &a.over, &spec, &grade)) != VDS_EXIT_OK)
        return code;
    vds_opt_problem p;
    if ((code = set_up(&a, &spec, so, &p)) != VDS_EXIT_OK)
        return code;
    vds_opt_result res;
    const vds_status st = vds_optimize(&spec.model, &p, NULL, &res);
    vds_warnings w;
    vds_warnings_init(&w);
    vds_check_vehicle(&spec, grade, &w);
    vds_check_optimum(&spec, &p, &res, &w);
    if (a.json)
        code = cli_print_json("optimize", so, result_json(&spec, &p, &res, grade, &w));
    else
        print_text(so, &spec, &p, &res);
    out_warnings_print("optimize", &w);
    if (st != VDS_OK)
        fprintf(stderr, "vds optimize: %s\n", vds_status_message(st));
    return code != VDS_EXIT_OK ? code : cli_exit_for_status(st);
}
