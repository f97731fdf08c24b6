/* vds eval: one instant through the model of Eqs. (3)-(30): given ratios, or a driveline (open
 * differentials, locked ratios, the VDS with the default budget); commands beyond a motor limit
 * are flagged. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "cli_common.h"
#include "commands.h"
#include "escape.h"
#include "outputs.h"
#include "vds/fair.h"
#include "vds/model.h"
#include "vds/qs_driveline.h"
#include "vds/warnings.h"

enum { EVAL_RATIOS = -1, EVAL_OPEN = 0, EVAL_LOCKED = 1, EVAL_VDS = 2 };

typedef struct {
    cli_vehicle_opt vehicle;
    const char *ratios;
    int driveline;
    cli_override_opt over;
    int json;
} eval_args;

static const cli_choice driveline_choices[] = {
    {"open", EVAL_OPEN, 0}, {"locked", EVAL_LOCKED, 0}, {"vds", EVAL_VDS, 0}, {NULL, 0, 0}};

static const cli_opt eval_opts[] = {
    CLI_VEHICLE_OPTIONS(eval_args, vehicle),
    {.name = "ratios", .kind = CLI_LIST, .offset = offsetof(eval_args, ratios), .metavar = "LIST",
     .help = "the gear ratios u_i of the driven wheels, in the vehicle's order (one value: every "
             "wheel)", .lo = 1e-6, .hi = 1e6, .group = "what"},
    {.name = "driveline", .kind = CLI_CHOICE, .offset = offsetof(eval_args, driveline),
     .metavar = "NAME", .help = "instead of --ratios: open differentials, every u_i = u_fd, or "
     "the VDS optimizer with the default budget (equal power to the open differentials)",
     .ival = EVAL_RATIOS, .deflt = "none", .choices = driveline_choices, .group = "what"},
    CLI_OVERRIDE_OPTIONS(eval_args, over),
    {.name = "json", .kind = CLI_SET, .offset = offsetof(eval_args, json),
     .help = "print one JSON object (docs/json-output.md)"},
};

static const cli_exit_doc eval_exits[] = {
    {0, cli_exit_ok},
    {1, cli_exit_usage},
    {2, cli_exit_input},
    {3, "the vehicle cannot move: immobilized or no equilibrium (the state is printed without "
        "slippages and forces), infeasible (vds), or motor-limited: the commands exceed a motor "
        "limit of the vehicle file (the state is printed and the limits named)"},
    {4, cli_exit_io},
    {5, cli_exit_numeric},
};

static const cli_command eval_cmd = {
    "eval",
    "Evaluates one instant: the gear ratios given (one per driven wheel, in the vehicle's wheel\n"
    "order, or one for every wheel), or a driveline (--driveline): generalized rolling radius\n"
    "(Eq. 24), kinematic discrepancy (Eq. 11), generalized slippage s_da (Eq. 26), tire\n"
    "slippages (Eq. 16), forces (Eq. 25), torques T = F r0, speeds, powers and the mobility\n"
    "index eta_vmp (Eq. 29). --mu, --radius, --F-sum and --grade change the conditions. Motor\n"
    "limits of the vehicle file: per wheel for given ratios and the VDS; one central motor with\n"
    "the wheels' limits summed for open and locked (docs/simulation.md); a command beyond one\n"
    "is flagged (status motor_limited, exit 3).\n",
    eval_opts, CLI_COUNT(eval_opts), eval_exits, CLI_COUNT(eval_exits)};

/* What was evaluated. */
typedef struct {
    int driveline;
    vds_state st;
    vds_status status;
    vds_opt_problem problem;      /* vds */
    unsigned wheel_limits[VDS_MAX_WHEELS]; /* per wheel (ratios, vds) */
    unsigned central_limits;      /* open, locked */
} eval_result;

static const char *driveline_word(int d)
{
    return d == EVAL_OPEN ? "open" : d == EVAL_LOCKED ? "locked" : d == EVAL_VDS ? "vds" : "ratios";
}

static void limits_text(unsigned f, char *buf, size_t cap)
{
    buf[0] = '\0';
    for (unsigned bit = VDS_LIMIT_TORQUE; bit <= VDS_LIMIT_POWER; bit <<= 1)
        if (f & bit) {
            const size_t len = strlen(buf);
            snprintf(buf + len, cap - len, "%s%s", len ? "," : "", vds_limit_name(bit));
        }
    if (!buf[0])
        snprintf(buf, cap, "-");
}

/* "speed limit", "speed and power limits" for a message. */
static void limits_words(unsigned f, char *buf, size_t cap)
{
    const char *w[3] = {"", "", ""};
    int n = 0;
    for (unsigned bit = VDS_LIMIT_TORQUE; bit <= VDS_LIMIT_POWER && n < 3; bit <<= 1)
        if (f & bit)
            w[n++] = vds_limit_name(bit);
    if (n == 0)
        snprintf(buf, cap, "no limit");
    else if (n == 1)
        snprintf(buf, cap, "%s limit", w[0]);
    else if (n == 2)
        snprintf(buf, cap, "%s and %s limits", w[0], w[1]);
    else
        snprintf(buf, cap, "%s, %s and %s limits", w[0], w[1], w[2]);
}

static double power_sum(const vds_state *st)
{
    double P = 0.0;
    for (size_t i = 0; i < st->n; ++i)
        P += st->power_W[i];
    return P;
}

static void print_text(cli_out *o, const vds_vehicle_spec *spec, const eval_result *e)
{
    const vds_state *st = &e->st;
    static const char *const what[4] = {"the given ratios (one motor per wheel)",
                                        "open differentials (unity ratio, one central motor)",
                                        "locked ratios u_i = u_fd (one central motor)",
                                        "the VDS optimizer (one motor per wheel)"};
    cli_out_printf(o, "vehicle %s, %zu driven wheels, omega_0 = %s rad/s, F_sum = %s N\n",
                   cli_text(spec->name).s, st->n, cli_fixed(spec->model.omega0_rad_s, 6).s,
                   cli_fixed(spec->model.F_sum_N, 3).s);
    cli_out_printf(o, "driveline         %s\n", what[e->driveline + 1]);
    if (e->driveline == EVAL_VDS)
        cli_out_printf(o, "normalization     power: sum T_i omega_i <= P = %s W (the open "
                          "differentials' wheel power)\n", cli_fixed(e->problem.power_W, 3).s);
    cli_out_printf(o, "status            %s\n", vds_status_word(e->status));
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
        cli_out_printf(o, "power [W]         %s   (sum T_i omega_i)\n", cli_fixed(power_sum(st), 3).s);
    }
    if (e->central_limits) {
        char lim[64];
        limits_text(e->central_limits, lim, sizeof lim);
        cli_out_printf(o, "central motor     beyond its %s limit (the wheels' limits summed)\n", lim);
    }
    cli_out_printf(o, "\n%-8s %9s %10s %10s %12s %12s %11s %12s %10s  %s\n", "wheel", "u", "m_H",
                   "s", "F_x [N]", "T [N m]", "omega [1/s]", "P [W]", "V_t [m/s]", "beyond limit");
    for (size_t i = 0; i < st->n; ++i) {
        char lim[64];
        limits_text(e->wheel_limits[i], lim, sizeof lim);
        cli_out_printf(o, "%-8s %9s %10s %10s %12s %12s %11s %12s %10s  %s\n",
                       cli_text(spec->info[i].name).s, cli_fixed(st->u[i], 5).s,
                       cli_fixed(st->m_H[i], 6).s, ok ? cli_fixed(st->s[i], 6).s : "-",
                       ok ? cli_fixed(st->F_x_N[i], 3).s : "-",
                       ok ? cli_fixed(st->torque_N_m[i], 3).s : "-",
                       cli_fixed(st->omega_rad_s[i], 4).s, ok ? cli_fixed(st->power_W[i], 2).s : "-",
                       cli_fixed(st->V_t_m_s[i], 5).s, lim);
    }
}

static cJSON *limits_json(unsigned f)
{
    cJSON *a = cJSON_CreateArray();
    for (unsigned bit = VDS_LIMIT_TORQUE; bit <= VDS_LIMIT_POWER; bit <<= 1)
        if (f & bit)
            cJSON_AddItemToArray(a, cJSON_CreateString(vds_limit_name(bit)));
    return a;
}

static cJSON *state_json(const vds_vehicle_spec *spec, const eval_result *e, double grade,
                         const vds_warnings *w)
{
    const vds_state *st = &e->st;
    cJSON *o = out_json_object();
    cJSON_AddStringToObject(o, "status", vds_status_word(e->status));
    cJSON_AddStringToObject(o, "driveline", driveline_word(e->driveline));
    cJSON_AddStringToObject(o, "vehicle", spec->name);
    if (e->driveline == EVAL_VDS) {
        cJSON_AddStringToObject(o, "normalization", "power");
        cli_json_number(o, "normalization_target", e->problem.power_W);
        char held[320];
        cJSON_AddStringToObject(o, "held_equal",
                                vds_fair_held_equal(VDS_NORM_POWER, NAN, VDS_DRIVELINE_OPEN,
                                                    spec->model.n, spec->model.u_fd, held,
                                                    sizeof held));
    }
    cli_json_number(o, "omega_0_rad_s", spec->model.omega0_rad_s);
    cli_json_number(o, "F_sum_N", spec->model.F_sum_N);
    cli_json_number(o, "grade_deg", grade);
    cli_json_number(o, "r_a0_m", st->r_a0_m);
    cli_json_number(o, "r_a0_star_m", st->r_a0_star_m);
    cli_json_number(o, "V_a_m_s", st->V_a_m_s);
    cli_json_number(o, "V_a_star_m_s", st->V_a_star_m_s);
    const int ok = st->status == VDS_OK;
    cli_json_number(o, "eta_vmp", ok ? st->eta_vmp : NAN);
    cli_json_number(o, "eta_vmp_eq30", ok ? st->eta_vmp_eq30 : NAN);
    cli_json_number(o, "s_dv", ok ? st->s_dv : NAN);
    cli_json_number(o, "s_da", ok ? st->s_da : NAN);
    cli_json_number(o, "V_x_m_s", ok ? st->V_x_m_s : NAN);
    cli_json_number(o, "residual_N", ok ? st->residual_N : NAN);
    cli_json_number(o, "power_W", ok ? power_sum(st) : NAN);
    unsigned all = e->central_limits;
    for (size_t i = 0; i < st->n; ++i)
        all |= e->wheel_limits[i];
    cJSON_AddItemToObject(o, "motor_limits_exceeded", limits_json(all));
    cJSON *wheels = cJSON_AddArrayToObject(o, "wheels");
    for (size_t i = 0; i < st->n; ++i) {
        cJSON *x = cJSON_CreateObject();
        cJSON_AddStringToObject(x, "name", spec->info[i].name);
        cli_json_number(x, "u", st->u[i]);
        cli_json_number(x, "m_H", st->m_H[i]);
        cli_json_number(x, "s", ok ? st->s[i] : NAN);
        cli_json_number(x, "F_x_N", ok ? st->F_x_N[i] : NAN);
        cli_json_number(x, "torque_N_m", ok ? st->torque_N_m[i] : NAN);
        cli_json_number(x, "omega_rad_s", st->omega_rad_s[i]);
        cli_json_number(x, "power_W", ok ? st->power_W[i] : NAN);
        cli_json_number(x, "V_t_m_s", st->V_t_m_s[i]);
        cJSON_AddItemToObject(x, "beyond_limits", limits_json(e->wheel_limits[i]));
        cJSON_AddItemToArray(wheels, x);
    }
    out_warnings_json(o, w);
    return o;
}

/* The driveline's state at the vehicle's conditions. Returns an exit code (0 also when the
 * state is a physical outcome other than motion). */
static int evaluate(const eval_args *a, const vds_vehicle_spec *spec, cli_out *so, int json,
                    eval_result *e)
{
    memset(e, 0, sizeof *e);
    e->driveline = a->driveline;
    if (a->driveline == EVAL_RATIOS) {
        double u[VDS_MAX_WHEELS];
        if (!cli_parse_list("eval", cli_find(&eval_cmd, "ratios"), a->ratios, spec->model.n, u))
            return VDS_EXIT_USAGE;
        e->status = vds_evaluate(&spec->model, u, NULL, &e->st);
    } else if (a->driveline == EVAL_VDS) {
        vds_opt_problem_for_vehicle(spec, VDS_NORM_POWER, &e->problem);
        const int code = cli_power_reference("eval", so, json, spec,
                                             "use vds optimize --norm power --sum P",
                                             &e->problem.power_W);
        if (code != VDS_EXIT_OK)
            return code;
        vds_opt_result r;
        e->status = vds_optimize(&spec->model, &e->problem, NULL, &r);
        e->st = r.state;
        e->st.status = e->status;
    } else {
        vds_qs_driveline d;
        const vds_qs_kind kind = a->driveline == EVAL_OPEN ? VDS_QS_OPEN : VDS_QS_LOCKED;
        if (vds_qs_driveline_init(&d, kind, spec, VDS_NORM_POWER, NAN, 1) != VDS_OK) {
            fprintf(stderr, "vds eval: the vehicle is not valid for the %s driveline\n",
                    driveline_word(a->driveline));
            return VDS_EXIT_INPUT;
        }
        e->status = vds_qs_driveline_step(&d, &spec->model, 0.0, &e->st, &e->central_limits);
        if (e->status == VDS_MOTOR_LIMITED)
            e->st.status = VDS_OK; /* the traction state is complete; the motors cannot hold it */
        return VDS_EXIT_OK;
    }
    if (vds_motor_limit_flags(spec, &e->st, e->wheel_limits) > 0 && e->status == VDS_OK)
        e->status = VDS_MOTOR_LIMITED;
    return VDS_EXIT_OK;
}

/* Warnings and the message of a motor limit. */
static void check(const vds_vehicle_spec *spec, const eval_result *e, double grade,
                  vds_warnings *w)
{
    vds_check_vehicle(spec, grade, w);
    if (e->driveline == EVAL_VDS) {
        vds_opt_result r;
        memset(&r, 0, sizeof r);
        r.status = e->status;
        r.state = e->st;
        r.norm = VDS_NORM_POWER;
        vds_check_optimum(spec, &e->problem, &r, w);
    } else {
        vds_check_state(spec, &e->st, e->driveline == EVAL_RATIOS ? "these ratios" : "this driveline",
                        w);
    }
    for (size_t i = 0; i < e->st.n; ++i)
        if (e->wheel_limits[i]) {
            char lim[64];
            limits_words(e->wheel_limits[i], lim, sizeof lim);
            const vds_wheel_info *m = &spec->info[i];
            vds_warn(w, "motor_limit",
                     "wheel %s: the command is beyond its motor's %s (|T| %.6g of %.6g N m, "
                     "omega %.6g of %.6g rad/s, T omega %.6g of %.6g W)",
                     m->name, lim, fabs(e->st.torque_N_m[i]), m->T_max_N_m, e->st.omega_rad_s[i],
                     m->omega_max_rad_s, e->st.power_W[i], m->P_max_W);
        }
    if (e->central_limits) {
        char lim[64];
        limits_words(e->central_limits, lim, sizeof lim);
        vds_warn(w, "motor_limit",
                 "the central motor (the wheels' limits summed) is beyond its %s", lim);
    }
}

int cmd_eval(cli_out *so, int argc, char **argv)
{
    eval_args a;
    const int parsed = cli_parse(&eval_cmd, so, argc, argv, &a);
    if (parsed != CLI_PARSED)
        return parsed == CLI_HELP ? VDS_EXIT_OK : VDS_EXIT_USAGE;
    if (!a.ratios && a.driveline == EVAL_RATIOS) {
        fprintf(stderr, "vds eval: give --ratios LIST or --driveline NAME; allowed drivelines: "
                        "open, locked, vds\n");
        return VDS_EXIT_USAGE;
    }
    vds_vehicle_spec spec;
    double grade = NAN;
    int code = cli_load_vehicle("eval", &a.vehicle, &spec);
    if (code != VDS_EXIT_OK ||
        (code = cli_apply_overrides("eval", &eval_cmd, &a.over, &spec, &grade)) != VDS_EXIT_OK)
        return code;
    eval_result e;
    if ((code = evaluate(&a, &spec, so, a.json, &e)) != VDS_EXIT_OK)
        return code;
    vds_warnings w;
    vds_warnings_init(&w);
    check(&spec, &e, grade, &w);
    if (a.json)
        code = cli_print_json("eval", so, state_json(&spec, &e, grade, &w));
    else
        print_text(so, &spec, &e);
    out_warnings_print("eval", &w);
    if (e.status != VDS_OK)
        fprintf(stderr, "vds eval: %s\n", vds_status_message(e.status));
    return code != VDS_EXIT_OK ? code : cli_exit_for_status(e.status);
}
