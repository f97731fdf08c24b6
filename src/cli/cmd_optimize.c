/* vds optimize: optimal virtual gear ratios for the vehicle's current conditions. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli_common.h"
#include "commands.h"
#include "vds/optimize.h"

static const char *const optimize_help =
    "usage: vds optimize [--vehicle FILE | --preset NAME] [--mu a,b,...] [--radius a,b,...]\n"
    "                    [--norm ratio-sum|mean-speed|power|none] [--sum VALUE]\n"
    "                    [--u-min U] [--u-max U] [--no-skid | --allow-skid] [--json]\n"
    "\n"
    "Finds the virtual gear ratios u_i (Eq. 23) that maximize eta_vmp (Eq. 30). eta is\n"
    "unbounded under u -> c u, so the problem is normalized (docs/optimizer.md):\n"
    "  ratio-sum   sum u_i = U            default U = n u_fd\n"
    "  mean-speed  sum 1/u_i = K          default K = n / u_fd\n"
    "  power       sum T_i omega_i = P    default P = the open-differential wheel power [W]\n"
    "  none        bounds only\n"
    "Constraints: u_min <= u_i <= u_max (default 0.1 u_fd .. 2 u_fd), no skid F_i >= 0\n"
    "(default), and the motor limits of the vehicle file (T_max_N_m, omega_max_rad_s, P_max_W).\n"
    "\n"
    "  --vehicle FILE   vehicle description (JSON, docs/vehicle-file.md)\n"
    "  --preset NAME    built-in vehicle; default paper-4x4\n"
    "  --mu LIST        n peak friction coefficients, replacing the file's mu_px\n"
    "  --radius LIST    n rolling radii in the driven mode [m], replacing the file's r0_m\n"
    "  --norm NAME      normalization; default ratio-sum\n"
    "  --sum VALUE      the normalization's target: U, K or P [W] (see above)\n"
    "  --u-min U        lower ratio bound for every wheel; default 0.1 u_fd\n"
    "  --u-max U        upper ratio bound for every wheel; default 2 u_fd\n"
    "  --no-skid        every F_i >= 0 (the default; exact optimum)\n"
    "  --allow-skid     wheels may skid (F_i < 0): non-convex, solved globally (exact, slower:\n"
    "                   0.1-15 ms; needs a finite --u-max), see docs/optimizer.md\n"
    "  --json           print one JSON object (docs/json-output.md)\n"
    "  --help           this text\n"
    "\n"
    "Exit codes: 0 ok, 1 usage, 2 invalid input, 3 immobilized or infeasible, 4 I/O,\n"
    "5 no convergence.\n";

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
                          const vds_opt_result *r)
{
    const int ok = r->status == VDS_OK;
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "status", vds_status_word(r->status));
    cJSON_AddStringToObject(o, "vehicle", spec->name);
    cJSON_AddStringToObject(o, "normalization", vds_normalization_name(p->norm));
    cli_json_number(o, "normalization_target", target_of(p));
    cJSON_AddBoolToObject(o, "no_skid", p->no_skid);
    cli_json_number(o, "omega_0", spec->model.omega0_rad_s);
    cli_json_number(o, "F_sum", spec->model.F_sum_N);
    cli_json_number(o, "eta_vmp", ok ? r->state.eta_vmp : NAN);
    cli_json_number(o, "V_x", ok ? r->state.V_x_m_s : NAN);
    cli_json_number(o, "V_a_star", spec->model.omega0_rad_s * vds_rolling_radius_base(&spec->model));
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
        cJSON *w = cJSON_CreateObject();
        cJSON_AddStringToObject(w, "name", spec->info[i].name);
        cli_json_number(w, "u", r->state.u[i]);
        cli_json_number(w, "omega", r->state.omega_rad_s[i]);
        cli_json_number(w, "torque", r->state.torque_N_m[i]);
        cli_json_number(w, "power", r->state.power_W[i]);
        cli_json_number(w, "s", r->state.s[i]);
        cli_json_number(w, "F_x", r->state.F_x_N[i]);
        cli_json_number(w, "m_H", r->state.m_H[i]);
        cJSON_AddItemToArray(wheels, w);
    }
    return o;
}

static void print_text(const vds_vehicle_spec *spec, const vds_opt_problem *p,
                       const vds_opt_result *r)
{
    printf("vehicle %s, %zu driven wheels, normalization %s", spec->name, spec->model.n,
           vds_normalization_name(p->norm));
    if (p->norm != VDS_NORM_NONE)
        printf(" = %.6g", target_of(p));
    printf(", %s\n", p->no_skid ? "no skid" : "skid allowed");
    printf("status   %s\n", vds_status_word(r->status));
    if (r->status != VDS_OK)
        return;
    printf("eta_vmp  %.6f   V_x %.6f m/s   s_da %.6f\n", r->state.eta_vmp, r->state.V_x_m_s,
           r->state.s_da);
    printf("\n%-8s %9s %11s %11s %11s %9s %11s  %s\n", "wheel", "u", "omega", "T [N m]",
           "P [W]", "s", "F_x [N]", "active");
    for (size_t i = 0; i < r->state.n; ++i) {
        char act[96] = "";
        for (unsigned bit = 1; bit <= VDS_ACTIVE_P_MAX; bit <<= 1)
            if (r->active[i] & bit) {
                if (act[0])
                    strncat(act, ",", sizeof act - strlen(act) - 1);
                strncat(act, vds_active_name(bit), sizeof act - strlen(act) - 1);
            }
        printf("%-8s %9.5f %11.5f %11.3f %11.2f %9.6f %11.3f  %s\n", spec->info[i].name,
               r->state.u[i], r->state.omega_rad_s[i], r->state.torque_N_m[i],
               r->state.power_W[i], r->state.s[i], r->state.F_x_N[i], act[0] ? act : "-");
    }
}

int cmd_optimize(int argc, char **argv)
{
    cli_args a;
    cli_vehicle_opt vo = {NULL, NULL};
    const char *mu = NULL, *radius = NULL, *norm_text = "ratio-sum", *sum = NULL;
    const char *u_min = NULL, *u_max = NULL;
    int json = 0, r, skid_flag = 0, no_skid = 1;
    cli_args_init(&a, "optimize", argc, argv);
    while ((r = cli_next(&a)) > 0) {
        const int v = cli_common_option(&a, &vo, optimize_help);
        if (v < 0)
            return VDS_EXIT_USAGE;
        if (v == 2)
            return VDS_EXIT_OK;
        if (v > 0)
            continue;
        const char **slot = NULL;
        if (cli_is(&a, "--mu")) {
            slot = &mu;
        } else if (cli_is(&a, "--radius")) {
            slot = &radius;
        } else if (cli_is(&a, "--norm")) {
            slot = &norm_text;
        } else if (cli_is(&a, "--sum")) {
            slot = &sum;
        } else if (cli_is(&a, "--u-min")) {
            slot = &u_min;
        } else if (cli_is(&a, "--u-max")) {
            slot = &u_max;
        } else if (cli_is(&a, "--no-skid") || cli_is(&a, "--allow-skid")) {
            if (!cli_no_value(&a))
                return VDS_EXIT_USAGE;
            const int want = cli_is(&a, "--no-skid");
            if (skid_flag && want != no_skid) {
                fprintf(stderr, "vds optimize: give --no-skid or --allow-skid, not both\n");
                return VDS_EXIT_USAGE;
            }
            skid_flag = 1;
            no_skid = want;
        } else if (cli_is(&a, "--json")) {
            if (!cli_no_value(&a))
                return VDS_EXIT_USAGE;
            json = 1;
        } else {
            return cli_unknown(&a);
        }
        if (slot && !(*slot = cli_value(&a)))
            return VDS_EXIT_USAGE;
    }
    if (r < 0)
        return VDS_EXIT_USAGE;
    vds_normalization norm;
    if (vds_normalization_parse(norm_text, &norm) != 0) {
        fprintf(stderr, "vds optimize: option --norm: value '%s' is not allowed; allowed: "
                        "ratio-sum, mean-speed, power, none\n", norm_text);
        return VDS_EXIT_USAGE;
    }
    vds_vehicle_spec spec;
    int code = cli_load_vehicle("optimize", &vo, &spec);
    if (code != VDS_EXIT_OK)
        return code;
    const size_t n = spec.model.n;
    double vals[VDS_MAX_WHEELS];
    if (mu) {
        if (!cli_parse_list("optimize", "--mu", mu, n, 0.0, 5.0, vals))
            return VDS_EXIT_USAGE;
        for (size_t i = 0; i < n; ++i)
            spec.model.wheel[i].traction.mu_px = vals[i];
    }
    if (radius) {
        if (!cli_parse_list("optimize", "--radius", radius, n, 0.0, 10.0, vals))
            return VDS_EXIT_USAGE;
        for (size_t i = 0; i < n; ++i)
            spec.model.wheel[i].r0_m = vals[i];
    }
    if ((mu || radius) && spec.speed_from_V_a_star) /* keep V_a* as the file gives it */
        spec.model.omega0_rad_s = vds_omega0_for_V_a_star(&spec.model, spec.V_a_star_m_s);
    vds_opt_problem p;
    vds_opt_problem_default(&spec.model, norm, &p);
    p.no_skid = no_skid;
    for (size_t i = 0; i < n; ++i) {
        p.T_max_N_m[i] = spec.info[i].T_max_N_m;
        p.omega_max_rad_s[i] = spec.info[i].omega_max_rad_s;
        p.P_max_W[i] = spec.info[i].P_max_W;
    }
    double x;
    if (u_min) {
        if (!cli_parse_double("optimize", "--u-min", u_min, -1e-300, 1e6, &x))
            return VDS_EXIT_USAGE;
        for (size_t i = 0; i < n; ++i)
            p.u_min[i] = x;
    }
    if (u_max) {
        if (!cli_parse_double("optimize", "--u-max", u_max, 0.0, 1e6, &x))
            return VDS_EXIT_USAGE;
        for (size_t i = 0; i < n; ++i)
            p.u_max[i] = x;
    }
    if (p.u_max[0] <= p.u_min[0]) {
        fprintf(stderr, "vds optimize: --u-max %.10g must be above --u-min %.10g\n", p.u_max[0],
                p.u_min[0]);
        return VDS_EXIT_USAGE;
    }
    if (sum) {
        if (norm == VDS_NORM_NONE) {
            fprintf(stderr, "vds optimize: option --sum has no meaning with --norm none\n");
            return VDS_EXIT_USAGE;
        }
        if (!cli_parse_double("optimize", "--sum", sum, 0.0, 1e12, &x))
            return VDS_EXIT_USAGE;
        if (norm == VDS_NORM_RATIO_SUM)
            p.ratio_sum = x;
        else if (norm == VDS_NORM_MEAN_SPEED)
            p.inv_ratio_sum = x;
        else
            p.power_W = x;
    }
    if (norm == VDS_NORM_POWER && !(p.power_W > 0.0)) {
        fprintf(stderr, "vds optimize: the power normalization's default reference is the "
                        "open-differential driveline, which is immobilized here; give --sum P\n");
        return VDS_EXIT_PHYSICS;
    }
    if (!p.no_skid && n > 8) {
        fprintf(stderr, "vds optimize: --allow-skid supports at most 8 wheels (the vehicle has %zu)\n", n);
        return VDS_EXIT_USAGE;
    }
    vds_opt_result res;
    const vds_status st = vds_optimize(&spec.model, &p, NULL, &res);
    if (json)
        code = cli_print_json(result_json(&spec, &p, &res));
    else
        print_text(&spec, &p, &res);
    if (st != VDS_OK)
        fprintf(stderr, "vds optimize: %s\n", vds_status_message(st));
    return code != VDS_EXIT_OK ? code : cli_exit_for_status(st);
}
