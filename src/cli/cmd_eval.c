/* vds eval: one configuration of ratios through the model of Eqs. (3)-(30). */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "cli_common.h"
#include "commands.h"
#include "escape.h"
#include "vds/model.h"

typedef struct {
    cli_vehicle_opt vehicle;
    const char *ratios;
    int json;
} eval_args;

static const cli_opt eval_opts[] = {
    CLI_VEHICLE_OPTIONS(eval_args, vehicle),
    {.name = "ratios", .kind = CLI_LIST, .offset = offsetof(eval_args, ratios), .metavar = "LIST",
     .help = "the gear ratios u_i of the driven wheels, in the vehicle's order", .lo = 1e-6, .hi = 1e6, .flags = CLI_REQUIRED},
    {.name = "json", .kind = CLI_SET, .offset = offsetof(eval_args, json),
     .help = "print one JSON object (docs/json-output.md)"},
};

static const cli_exit_doc eval_exits[] = {
    {0, cli_exit_ok},
    {1, cli_exit_usage},
    {2, cli_exit_input},
    {3, "the vehicle cannot move with these ratios: immobilized or no equilibrium (the state "
        "is printed without slippages and forces)"},
    {4, cli_exit_io},
    {5, cli_exit_numeric},
};

static const cli_command eval_cmd = {
    "eval",
    "Evaluates one set of gear ratios (one per driven wheel, in the vehicle's wheel\n"
    "order): generalized rolling radius (Eq. 24), kinematic discrepancy (Eq. 11),\n"
    "generalized slippage s_da from Eq. (26), tire slippages (Eq. 16), forces\n"
    "(Eq. 25), torques T = F r0, velocities and the mobility index eta_vmp (Eq. 29).\n",
    eval_opts, CLI_COUNT(eval_opts), eval_exits, CLI_COUNT(eval_exits)};

static void print_text(cli_out *o, const vds_vehicle_spec *spec, const vds_state *st)
{
    cli_out_printf(o, "vehicle %s, %zu driven wheels, omega_0 = %s rad/s, F_sum = %s N\n",
                   cli_text(spec->name).s, st->n, cli_fixed(spec->model.omega0_rad_s, 6).s,
                   cli_fixed(spec->model.F_sum_N, 3).s);
    cli_out_printf(o, "status            %s\n", vds_status_word(st->status));
    cli_out_printf(o, "r_a0 [m]          %s   (Eq. 24)\n", cli_fixed(st->r_a0_m, 9).s);
    cli_out_printf(o, "r_a0* [m]         %s   (Eq. 27)\n", cli_fixed(st->r_a0_star_m, 9).s);
    cli_out_printf(o, "V_a [m/s]         %s\n", cli_fixed(st->V_a_m_s, 6).s);
    cli_out_printf(o, "V_a* [m/s]        %s\n", cli_fixed(st->V_a_star_m_s, 6).s);
    const int ok = st->status == VDS_OK;
    if (ok) {
        cli_out_printf(o, "s_da              %s   (Eq. 26)\n", cli_fixed(st->s_da, 6).s);
        cli_out_printf(o, "V_x [m/s]         %s\n", cli_fixed(st->V_x_m_s, 6).s);
        cli_out_printf(o, "eta_vmp           %s   (Eq. 29; Eq. 30 gives %s)\n",
                       cli_fixed(st->eta_vmp, 6).s, cli_fixed(st->eta_vmp_eq30, 6).s);
        cli_out_printf(o, "s_dv              %s   (Eq. 22)\n", cli_fixed(st->s_dv, 6).s);
    }
    cli_out_printf(o, "\n%-8s %9s %10s %10s %12s %12s %10s\n", "wheel", "u", "m_H", "s",
                   "F_x [N]", "T [N m]", "V_t [m/s]");
    for (size_t i = 0; i < st->n; ++i)
        cli_out_printf(o, "%-8s %9s %10s %10s %12s %12s %10s\n", cli_text(spec->info[i].name).s,
                       cli_fixed(st->u[i], 5).s, cli_fixed(st->m_H[i], 6).s,
                       ok ? cli_fixed(st->s[i], 6).s : "-", ok ? cli_fixed(st->F_x_N[i], 3).s : "-",
                       ok ? cli_fixed(st->torque_N_m[i], 3).s : "-", cli_fixed(st->V_t_m_s[i], 5).s);
}

static cJSON *state_json(const vds_vehicle_spec *spec, const vds_state *st)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "status", vds_status_word(st->status));
    cJSON_AddStringToObject(o, "vehicle", spec->name);
    cli_json_number(o, "omega_0", spec->model.omega0_rad_s);
    cli_json_number(o, "F_sum", spec->model.F_sum_N);
    cli_json_number(o, "r_a0", st->r_a0_m);
    cli_json_number(o, "r_a0_star", st->r_a0_star_m);
    cli_json_number(o, "V_a", st->V_a_m_s);
    cli_json_number(o, "V_a_star", st->V_a_star_m_s);
    const int ok = st->status == VDS_OK;
    cli_json_number(o, "eta_vmp", ok ? st->eta_vmp : NAN);
    cli_json_number(o, "eta_vmp_eq30", ok ? st->eta_vmp_eq30 : NAN);
    cli_json_number(o, "s_dv", ok ? st->s_dv : NAN);
    cli_json_number(o, "s_da", ok ? st->s_da : NAN);
    cli_json_number(o, "V_x", ok ? st->V_x_m_s : NAN);
    cli_json_number(o, "residual_N", ok ? st->residual_N : NAN);
    cJSON *wheels = cJSON_AddArrayToObject(o, "wheels");
    for (size_t i = 0; i < st->n; ++i) {
        cJSON *w = cJSON_CreateObject();
        cJSON_AddStringToObject(w, "name", spec->info[i].name);
        cli_json_number(w, "u", st->u[i]);
        cli_json_number(w, "m_H", st->m_H[i]);
        cli_json_number(w, "s", ok ? st->s[i] : NAN);
        cli_json_number(w, "F_x", ok ? st->F_x_N[i] : NAN);
        cli_json_number(w, "torque", ok ? st->torque_N_m[i] : NAN);
        cli_json_number(w, "omega", st->omega_rad_s[i]);
        cli_json_number(w, "V_t", st->V_t_m_s[i]);
        cJSON_AddItemToArray(wheels, w);
    }
    return o;
}

int cmd_eval(cli_out *so, int argc, char **argv)
{
    eval_args a;
    const int parsed = cli_parse(&eval_cmd, so, argc, argv, &a);
    if (parsed != CLI_PARSED)
        return parsed == CLI_HELP ? VDS_EXIT_OK : VDS_EXIT_USAGE;
    vds_vehicle_spec spec;
    int code = cli_load_vehicle("eval", &a.vehicle, &spec);
    if (code != VDS_EXIT_OK)
        return code;
    double u[VDS_MAX_WHEELS];
    if (!cli_parse_list("eval", cli_find(&eval_cmd, "ratios"), a.ratios, spec.model.n, u))
        return VDS_EXIT_USAGE;
    vds_state st;
    const vds_status status = vds_evaluate(&spec.model, u, NULL, &st);
    if (a.json)
        code = cli_print_json("eval", so, state_json(&spec, &st));
    else
        print_text(so, &spec, &st);
    if (status != VDS_OK)
        fprintf(stderr, "vds eval: %s\n", vds_status_message(status));
    return code != VDS_EXIT_OK ? code : cli_exit_for_status(status);
}
