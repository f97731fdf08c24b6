/* vds eval: one configuration of ratios through the model of Eqs. (3)-(30). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli_common.h"
#include "commands.h"
#include "vds/model.h"

static const char *const eval_help =
    "usage: vds eval [--vehicle FILE | --preset NAME] --ratios u1,...,un [--json]\n"
    "\n"
    "Evaluates one set of gear ratios (one per driven wheel, in the vehicle's wheel\n"
    "order): generalized rolling radius (Eq. 24), kinematic discrepancy (Eq. 11),\n"
    "generalized slippage s_da from Eq. (26), tire slippages (Eq. 16), forces\n"
    "(Eq. 25), torques T = F r0, velocities and the mobility index eta_vmp (Eq. 29).\n"
    "\n"
    "  --vehicle FILE   vehicle description (JSON, docs/vehicle-file.md)\n"
    "  --preset NAME    built-in vehicle; default paper-4x4\n"
    "  --ratios LIST    n comma-separated ratios u_i > 0\n"
    "  --json           print one JSON object (docs/json-output.md)\n"
    "  --help           this text\n"
    "\n"
    "Exit codes: 0 ok, 1 usage, 2 invalid input, 3 immobilized, 4 I/O, 5 no convergence.\n";

static void print_text(const vds_vehicle_spec *spec, const vds_state *st)
{
    printf("vehicle %s, %zu driven wheels, omega_0 = %.6f rad/s, F_sum = %.3f N\n", spec->name,
           st->n, spec->model.omega0_rad_s, spec->model.F_sum_N);
    printf("status            %s\n", vds_status_word(st->status));
    printf("r_a0 [m]          %.9f   (Eq. 24)\n", st->r_a0_m);
    printf("r_a0* [m]         %.9f   (Eq. 27)\n", st->r_a0_star_m);
    printf("V_a [m/s]         %.6f\n", st->V_a_m_s);
    printf("V_a* [m/s]        %.6f\n", st->V_a_star_m_s);
    if (st->status == VDS_OK) {
        printf("s_da              %.6f   (Eq. 26)\n", st->s_da);
        printf("V_x [m/s]         %.6f\n", st->V_x_m_s);
        printf("eta_vmp           %.6f   (Eq. 29; Eq. 30 gives %.6f)\n", st->eta_vmp,
               st->eta_vmp_eq30);
        printf("s_dv              %.6f   (Eq. 22)\n", st->s_dv);
    }
    printf("\n%-8s %9s %10s %10s %12s %12s %10s\n", "wheel", "u", "m_H", "s", "F_x [N]",
           "T [N m]", "V_t [m/s]");
    for (size_t i = 0; i < st->n; ++i) {
        if (st->status == VDS_OK)
            printf("%-8s %9.5f %10.6f %10.6f %12.3f %12.3f %10.5f\n", spec->info[i].name, st->u[i],
                   st->m_H[i], st->s[i], st->F_x_N[i], st->torque_N_m[i], st->V_t_m_s[i]);
        else
            printf("%-8s %9.5f %10.6f %10s %12s %12s %10.5f\n", spec->info[i].name, st->u[i],
                   st->m_H[i], "-", "-", "-", st->V_t_m_s[i]);
    }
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

int cmd_eval(int argc, char **argv)
{
    cli_args a;
    cli_vehicle_opt vo = {NULL, NULL};
    const char *ratios = NULL;
    int json = 0, r;
    cli_args_init(&a, "eval", argc, argv);
    while ((r = cli_next(&a)) > 0) {
        const int v = cli_common_option(&a, &vo, eval_help);
        if (v < 0)
            return VDS_EXIT_USAGE;
        if (v == 2)
            return VDS_EXIT_OK;
        if (v > 0)
            continue;
        if (cli_is(&a, "--ratios")) {
            if (!(ratios = cli_value(&a)))
                return VDS_EXIT_USAGE;
        } else if (cli_is(&a, "--json")) {
            if (!cli_no_value(&a))
                return VDS_EXIT_USAGE;
            json = 1;
        } else {
            return cli_unknown(&a);
        }
    }
    if (r < 0)
        return VDS_EXIT_USAGE;
    vds_vehicle_spec spec;
    int code = cli_load_vehicle("eval", &vo, &spec);
    if (code != VDS_EXIT_OK)
        return code;
    if (!ratios) {
        fprintf(stderr, "vds eval: option --ratios is required: %zu comma-separated ratios > 0 (see vds eval --help)\n",
                spec.model.n);
        return VDS_EXIT_USAGE;
    }
    double u[VDS_MAX_WHEELS];
    if (!cli_parse_list("eval", "--ratios", ratios, spec.model.n, 0.0, 1e6, u))
        return VDS_EXIT_USAGE;
    vds_state st;
    const vds_status status = vds_evaluate(&spec.model, u, NULL, &st);
    if (json)
        code = cli_print_json(state_json(&spec, &st));
    else
        print_text(&spec, &st);
    if (status != VDS_OK)
        fprintf(stderr, "vds eval: %s\n", vds_status_message(status));
    return code != VDS_EXIT_OK ? code : cli_exit_for_status(status);
}
