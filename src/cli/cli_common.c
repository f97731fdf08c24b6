#include "cli_common.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "escape.h"
#include "vds/driveline.h"
#include "vds/terrain_file.h"

const char cli_exit_ok[] = "success";
const char cli_exit_usage[] =
    "bad command line: unknown option, missing or malformed value, value out of range";
const char cli_exit_input[] =
    "invalid input file: syntax, unknown key, missing field, value out of range";
const char cli_exit_io[] =
    "a file cannot be read or written (standard output included), or out of memory";
const char cli_exit_numeric[] = "a solver did not converge; the message says which and where "
                                 "(with valid input, a bug: please report it)";

int cli_apply_overrides(const char *cmd, const cli_command *c, const cli_override_opt *o,
                        vds_vehicle_spec *spec, double *grade_deg)
{
    const size_t n = spec->model.n;
    double vals[VDS_MAX_WHEELS];
    *grade_deg = NAN;
    if (o->mu) {
        if (!cli_parse_list(cmd, cli_find(c, "mu"), o->mu, n, vals))
            return VDS_EXIT_USAGE;
        for (size_t i = 0; i < n; ++i)
            spec->model.wheel[i].traction.mu_px = vals[i];
    }
    if (o->radius) {
        if (!cli_parse_list(cmd, cli_find(c, "radius"), o->radius, n, vals))
            return VDS_EXIT_USAGE;
        for (size_t i = 0; i < n; ++i)
            spec->model.wheel[i].r0_m = vals[i];
        if (spec->speed_from_V_a_star) /* keep V_a* as the file gives it */
            spec->model.omega0_rad_s = vds_omega0_for_V_a_star(&spec->model, spec->V_a_star_m_s);
    }
    if (!isnan(o->F_sum_N)) /* at the file's grade: --grade then changes the grade part */
        spec->model.F_sum_N = o->F_sum_N;
    if (!isnan(o->grade_deg)) {
        const double old = spec->resistance_from_parts ? spec->resistance.grade_deg : 0.0;
        const double rad = 3.14159265358979323846 / 180.0;
        const double F = spec->model.F_sum_N +
                         spec->mass_kg * spec->g_m_s2 * (sin(o->grade_deg * rad) - sin(old * rad));
        if (!(fabs(F) <= VDS_F_SUM_MAX_N)) {
            fprintf(stderr, "vds %s: option --grade: value %.10g gives F_sum = %.6g N; allowed: "
                            "|F_sum| <= 1e9 N\n", cmd, o->grade_deg, F);
            return VDS_EXIT_USAGE;
        }
        spec->model.F_sum_N = F;
        spec->resistance.grade_deg = o->grade_deg;
        *grade_deg = o->grade_deg;
    }
    if (vds_vehicle_check(&spec->model) != VDS_OK) {
        fprintf(stderr, "vds %s: the vehicle with --mu, --radius, --F-sum or --grade is outside the "
                        "model's domain (docs/vehicle-file.md)\n", cmd);
        return VDS_EXIT_USAGE;
    }
    return VDS_EXIT_OK;
}

void cli_course_to_config(const cli_course_opt *c, vds_sim_config *cfg)
{
    cfg->seed = (unsigned long)c->seed;
    cfg->distance_m = c->distance_m;
    cfg->dx_m = c->dx_m;
}

int cli_load_course(const char *cmd, const cli_course_opt *c, const vds_vehicle_spec *veh,
                    vds_terrain_spec *ter)
{
    if (c->distance_m / c->dx_m > 2e7) {
        fprintf(stderr, "vds %s: --distance %.10g / --step %.10g = %.3g steps; allowed: at most 2e7\n",
                cmd, c->distance_m, c->dx_m, c->distance_m / c->dx_m);
        return VDS_EXIT_USAGE;
    }
    if (c->terrain_file) {
        char err[VDS_ERRMSG_LEN];
        const vds_status st = vds_terrain_read_file(c->terrain_file, veh, ter, err);
        if (st != VDS_OK) {
            fprintf(stderr, "vds %s: %s\n", cmd, err);
            return cli_exit_for_status(st);
        }
    } else if (vds_terrain_preset(c->terrain_preset, ter) != 0) {
        fprintf(stderr, "vds %s: option --terrain-preset: unknown preset '%s'; allowed: %s\n", cmd,
                cli_text(c->terrain_preset).s, vds_terrain_preset_names());
        return VDS_EXIT_USAGE;
    }
    return VDS_EXIT_OK;
}

int cli_load_vehicle(const char *cmd, const cli_vehicle_opt *v, vds_vehicle_spec *spec)
{
    if (v->file) {
        char err[VDS_ERRMSG_LEN];
        const vds_status st = vds_vehicle_read_file(v->file, spec, err);
        if (st != VDS_OK) {
            fprintf(stderr, "vds %s: %s\n", cmd, err);
            return cli_exit_for_status(st);
        }
        return VDS_EXIT_OK;
    }
    if (vds_vehicle_preset(v->preset, spec) != VDS_OK) {
        fprintf(stderr, "vds %s: option --preset: unknown preset '%s'; allowed: %s\n", cmd,
                cli_text(v->preset).s, vds_vehicle_preset_names());
        return VDS_EXIT_USAGE;
    }
    return VDS_EXIT_OK;
}

int cli_power_reference(const char *cmd, cli_out *o, int json, const vds_vehicle_spec *spec,
                        const char *way_out, double *P_W)
{
    vds_state open;
    const vds_status st = vds_open_differential(&spec->model, &open);
    *P_W = 0.0;
    if (st == VDS_OK) {
        for (size_t i = 0; i < spec->model.n; ++i)
            *P_W += open.power_W[i];
        return VDS_EXIT_OK;
    }
    char msg[400];
    snprintf(msg, sizeof msg, "the power normalization's default budget is the open "
             "differentials' wheel power, and the open differentials are %s here (%s); %s",
             vds_status_word(st), vds_status_message(st), way_out);
    fprintf(stderr, "vds %s: %s\n", cmd, msg);
    if (json) {
        cJSON *j = cJSON_CreateObject();
        if (j) {
            cJSON_AddNumberToObject(j, "schema_version", 2);
            cJSON_AddStringToObject(j, "command", cmd);
            cJSON_AddStringToObject(j, "status", vds_status_word(st));
            cJSON_AddStringToObject(j, "message", msg);
        }
        const int code = cli_print_json(cmd, o, j);
        if (code != VDS_EXIT_OK)
            return code;
    }
    return VDS_EXIT_PHYSICS;
}

int cli_check_last_seed(const char *cmd, long seed, long runs)
{
    const double last = (double)seed + (double)runs - 1.0;
    if (last <= 4294967295.0)
        return VDS_EXIT_OK;
    fprintf(stderr, "vds %s: options --seed %ld and --runs %ld: the last seed would be %.0f; "
                    "allowed: seeds up to 4294967295\n", cmd, seed, runs, last);
    return VDS_EXIT_USAGE;
}

int cli_exit_for_status(vds_status st)
{
    switch (st) {
    case VDS_OK: return VDS_EXIT_OK;
    case VDS_IMMOBILIZED:
    case VDS_NO_EQUILIBRIUM:
    case VDS_INFEASIBLE:
    case VDS_MOTOR_LIMITED: return VDS_EXIT_PHYSICS;
    case VDS_BUDGET_REACHED: return VDS_EXIT_NUMERIC;
    case VDS_ERR_NO_CONVERGENCE: return VDS_EXIT_NUMERIC;
    case VDS_ERR_IO:
    case VDS_ERR_NOMEM: return VDS_EXIT_IO;
    case VDS_ERR_UNKNOWN_NAME:
    case VDS_ERR_CONFIG: return VDS_EXIT_USAGE;
    case VDS_ERR_INPUT:
    case VDS_ERR_INVALID:
    case VDS_ERR_WHEEL_COUNT: return VDS_EXIT_INPUT;
    }
    return VDS_EXIT_NUMERIC;
}

int cli_print_json(const char *cmd, cli_out *o, cJSON *obj)
{
    char *text = obj ? cJSON_Print(obj) : NULL;
    cJSON_Delete(obj);
    if (!text) {
        fprintf(stderr, "vds %s: out of memory while writing JSON\n", cmd);
        return VDS_EXIT_IO;
    }
    cli_out_puts(o, text);
    cli_out_putc(o, '\n');
    free(text);
    return VDS_EXIT_OK; /* a failed write is reported when o is closed */
}

void cli_json_number(cJSON *obj, const char *key, double v)
{
    cJSON_AddItemToObject(obj, key, cli_json_value(v));
}

cJSON *cli_json_value(double v)
{
    /* cJSON prints -0 as "-0": every output prints 0 (docs/hardening.md, "Never NaN") */
    return isfinite(v) ? cJSON_CreateNumber(v == 0.0 ? 0.0 : v) : cJSON_CreateNull();
}
