/* vds simulate: the 1000 m course, open differentials against locked ratios and the VDS. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "cli_common.h"
#include "commands.h"
#include "vds/simulate.h"
#include "vds/terrain_file.h"

static const char *const simulate_help =
    "usage: vds simulate [--vehicle FILE | --preset NAME] [--terrain FILE | --terrain-preset nsl]\n"
    "                    [--distance M] [--step M] [--seed S] [--drivelines open,locked,vds]\n"
    "                    [--norm ratio-sum|mean-speed|power] [--sum VALUE] [--allow-skid]\n"
    "                    [--runs N] [--threads T] [--csv FILE] [--json]\n"
    "\n"
    "Drives the vehicle over a stochastic course (quasi-static, stepping along distance; every\n"
    "driveline on the same terrain) and compares open differentials, locked ratios (u_fd) and\n"
    "the VDS optimizer: the paper's Figs. 8-13, Tables 3-4 and Eq. (31). omega_0 is held at the\n"
    "value that gives the vehicle's V_a* (4.4705 m/s for paper-4x4); eta = V_x / V_a*.\n"
    "\n"
    "  --vehicle FILE        vehicle description (docs/vehicle-file.md)\n"
    "  --preset NAME         built-in vehicle; default paper-4x4\n"
    "  --terrain FILE        terrain description (docs/terrain-file.md)\n"
    "  --terrain-preset NAME built-in terrain; default nsl\n"
    "  --distance M          course length [m], 0 < M <= 1e6; default 1000\n"
    "  --step M              step along the course [m], 0 < M <= 10; default 0.02\n"
    "  --seed S              terrain seed, 0 to 4294967295; default 1\n"
    "  --drivelines LIST     any of open, locked, vds; default all three\n"
    "  --norm NAME           VDS normalization (docs/optimizer.md); default ratio-sum\n"
    "  --sum VALUE           ratio-sum U or mean-speed K; default n u_fd or n / u_fd\n"
    "                        (power always uses the open driveline's power at each instant)\n"
    "  --allow-skid          let the VDS skid wheels (slow: 2^n structures per step)\n"
    "  --runs N              Monte Carlo over seeds S .. S+N-1 (1 to 100000); default 1\n"
    "  --threads T           threads for --runs (OpenMP); default all cores; results do not\n"
    "                        depend on it\n"
    "  --csv FILE            one run: the series per step; several runs: one row per run\n"
    "  --json                print one JSON object (docs/json-output.md)\n"
    "  --help                this text\n"
    "\n"
    "Exit codes: 0 ok, 1 usage, 2 invalid input, 4 I/O.\n";

static int parse_drivelines(const char *text, unsigned *mask)
{
    *mask = 0;
    const char *p = text;
    while (*p) {
        const char *comma = strchr(p, ',');
        const size_t len = comma ? (size_t)(comma - p) : strlen(p);
        int found = -1;
        for (int d = 0; d < VDS_N_DRIVELINES; ++d)
            if (strlen(vds_driveline_name(d)) == len && strncmp(p, vds_driveline_name(d), len) == 0)
                found = d;
        if (found < 0) {
            fprintf(stderr, "vds simulate: option --drivelines: '%.*s' is not allowed; allowed: "
                            "open, locked, vds\n", (int)len, p);
            return 0;
        }
        *mask |= 1u << found;
        if (!comma)
            break;
        p = comma + 1;
    }
    if (!*mask) {
        fprintf(stderr, "vds simulate: option --drivelines: empty; allowed: open, locked, vds\n");
        return 0;
    }
    return 1;
}

static void stats_json(cJSON *o, const vds_sim_stats *s, int n_axles)
{
    cJSON_AddNumberToObject(o, "steps", (double)s->steps);
    cli_json_number(o, "immobilized_fraction", s->immobilized_fraction);
    cli_json_number(o, "eta_mean", s->eta_mean);
    cli_json_number(o, "eta_std", s->eta_std);
    cli_json_number(o, "eta_min", s->eta_min);
    cli_json_number(o, "eta_max", s->eta_max);
    cli_json_number(o, "V_mean", s->V_mean);
    cli_json_number(o, "V_std", s->V_std);
    cli_json_number(o, "V_min", s->V_min);
    cli_json_number(o, "V_max", s->V_max);
    cli_json_number(o, "V_time_mean", s->V_time_mean);
    cli_json_number(o, "slip_power_loss_mean", s->slip_power_loss_mean_W);
    cli_json_number(o, "tractive_efficiency_mean", s->tractive_efficiency_mean);
    cJSON *a = cJSON_AddArrayToObject(o, "dF_LR_max_per_axle");
    for (int k = 0; k < n_axles; ++k)
        cJSON_AddItemToArray(a, cJSON_CreateNumber(s->dF_LR_max_N[k]));
    cli_json_number(o, "dF_LR_max", s->dF_LR_max_all_N);
    cli_json_number(o, "alpha_max_deg", s->alpha_max_deg);
}

static cJSON *result_json(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                          const vds_sim_result *r, const vds_mc_summary *mc)
{
    const vds_sim_config *c = &r->config;
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "vehicle", veh->name);
    cJSON_AddStringToObject(o, "terrain", ter->name);
    cJSON_AddNumberToObject(o, "seed", (double)c->seed);
    cli_json_number(o, "distance", c->distance_m);
    cli_json_number(o, "step", c->dx_m);
    cJSON_AddNumberToObject(o, "steps", (double)r->n_points);
    cJSON_AddStringToObject(o, "normalization", vds_normalization_name(c->norm));
    cJSON_AddBoolToObject(o, "no_skid", c->no_skid);
    cli_json_number(o, "V_a_star", veh->model.omega0_rad_s * vds_rolling_radius_base(&veh->model));
    cJSON *dl = cJSON_AddObjectToObject(o, "drivelines");
    for (int d = 0; d < VDS_N_DRIVELINES; ++d)
        if ((c->drivelines >> d) & 1u)
            stats_json(cJSON_AddObjectToObject(dl, vds_driveline_name(d)), &r->stats[d], r->n_axles);
    cli_json_number(o, "gain_percent", r->gain_percent);
    cli_json_number(o, "gain_V_percent", r->gain_V_percent);
    cJSON_AddNumberToObject(o, "paired_steps", (double)r->paired_steps);
    const int has_vds = (c->drivelines >> VDS_DRIVELINE_VDS) & 1u;
    cli_json_number(o, "dF_LR_max", has_vds ? r->stats[VDS_DRIVELINE_VDS].dF_LR_max_all_N : NAN);
    cli_json_number(o, "alpha_max_deg", has_vds ? r->stats[VDS_DRIVELINE_VDS].alpha_max_deg : NAN);
    if (mc) {
        cJSON *m = cJSON_AddObjectToObject(o, "monte_carlo");
        cJSON_AddNumberToObject(m, "runs", (double)mc->runs);
        cJSON_AddNumberToObject(m, "seed_first", (double)c->seed);
        cli_json_number(m, "gain_mean", mc->gain_mean);
        cli_json_number(m, "gain_std", mc->gain_std);
        cJSON *ci = cJSON_AddArrayToObject(m, "gain_ci95");
        cJSON_AddItemToArray(ci, cJSON_CreateNumber(isfinite(mc->gain_ci95_lo) ? mc->gain_ci95_lo : 0));
        cJSON_AddItemToArray(ci, cJSON_CreateNumber(isfinite(mc->gain_ci95_hi) ? mc->gain_ci95_hi : 0));
        if (!isfinite(mc->gain_ci95_lo)) {
            cJSON_DeleteItemFromObject(m, "gain_ci95");
            cJSON_AddNullToObject(m, "gain_ci95");
        }
        cJSON *em = cJSON_AddObjectToObject(m, "eta_mean");
        for (int d = 0; d < VDS_N_DRIVELINES; ++d)
            if ((c->drivelines >> d) & 1u)
                cli_json_number(em, vds_driveline_name(d), mc->eta_mean[d]);
    }
    return o;
}

static void print_text(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                       const vds_sim_result *r, const vds_mc_summary *mc)
{
    const vds_sim_config *c = &r->config;
    printf("vehicle %s on terrain %s: %.6g m in steps of %.6g m (%zu steps), seed %lu%s\n",
           veh->name, ter->name, c->distance_m, c->dx_m, r->n_points, c->seed,
           mc ? " (first run)" : "");
    printf("VDS normalization %s, %s\n\n", vds_normalization_name(c->norm),
           c->no_skid ? "no skid" : "skid allowed");
    printf("%-7s %9s %8s %8s %8s %9s %9s %9s %10s %9s\n", "", "eta mean", "eta std", "eta min",
           "eta max", "V [m/s]", "immob.", "loss [W]", "dF_LR [N]", "alpha [deg]");
    for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
        if (!((c->drivelines >> d) & 1u))
            continue;
        const vds_sim_stats *s = &r->stats[d];
        printf("%-7s %9.4f %8.4f %8.4f %8.4f %9.4f %9.4f %9.0f %10.0f %9.4f\n",
               vds_driveline_name(d), s->eta_mean, s->eta_std, s->eta_min, s->eta_max, s->V_mean,
               s->immobilized_fraction, s->slip_power_loss_mean_W, s->dF_LR_max_all_N,
               s->alpha_max_deg);
    }
    if (isfinite(r->gain_percent))
        printf("\nTables 3-4 layout (means over the %zu steps where both move): VDS %.4f vs open %.4f (eta), %.4f vs %.4f m/s (V_x): "
               "%+.2f %% (paper: 1.0462 vs 0.8972, +16.61 %%)\n", r->paired_steps, r->eta_vds_paired,
               r->eta_open_paired, r->eta_vds_paired * (veh->model.omega0_rad_s *
               vds_rolling_radius_base(&veh->model)), r->eta_open_paired *
               (veh->model.omega0_rad_s * vds_rolling_radius_base(&veh->model)), r->gain_percent);
    if (mc)
        printf("Monte Carlo, %zu runs: mean gain %+.3f %%, 95 %% CI [%+.3f, %+.3f] %%\n",
               mc->runs, mc->gain_mean, mc->gain_ci95_lo, mc->gain_ci95_hi);
}

static int write_series_csv(const char *path, const vds_vehicle_spec *veh, const vds_sim_result *r)
{
    FILE *f = cli_open_output("simulate", path);
    if (!f)
        return VDS_EXIT_IO;
    const size_t n = r->n_points, nw = r->n_wheels;
    static const char *const q[] = {"u", "s", "F", "T", "omega"};
    fprintf(f, "x_m");
    for (size_t i = 0; i < nw; ++i)
        fprintf(f, ",mu_%s,r_%s", veh->info[i].name, veh->info[i].name);
    for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
        if (!r->eta[d])
            continue;
        const char *dn = vds_driveline_name(d);
        fprintf(f, ",%s_status,%s_eta,%s_V_x", dn, dn, dn);
        for (size_t k = 0; k < 5; ++k)
            for (size_t i = 0; i < nw; ++i)
                fprintf(f, ",%s_%s_%s", dn, q[k], veh->info[i].name);
    }
    fputc('\n', f);
    for (size_t j = 0; j < n; ++j) {
        fprintf(f, "%.6f", (double)j * r->config.dx_m);
        for (size_t i = 0; i < nw; ++i)
            fprintf(f, ",%.8g,%.8g", r->terrain.mu_px[i * n + j],
                    veh->model.wheel[i].r0_m * r->terrain.r_factor[i * n + j]);
        for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
            if (!r->eta[d])
                continue;
            const int ok = r->status[d][j] == 0;
            fprintf(f, ",%s", ok ? "ok" : r->status[d][j] == VDS_IMMOBILIZED ? "immobilized"
                                                                              : "infeasible");
            if (ok)
                fprintf(f, ",%.8g,%.8g", r->eta[d][j], r->V[d][j]);
            else
                fprintf(f, ",,");
            const double *cols[5] = {r->u[d], r->s[d], r->F[d], r->T[d], r->omega[d]};
            for (size_t k = 0; k < 5; ++k)
                for (size_t i = 0; i < nw; ++i) {
                    if (ok)
                        fprintf(f, ",%.8g", cols[k][i * n + j]);
                    else
                        fputc(',', f);
                }
        }
        fputc('\n', f);
    }
    return cli_close_output("simulate", path, f);
}

static int write_runs_csv(const char *path, const vds_sim_result *runs, size_t nr)
{
    FILE *f = cli_open_output("simulate", path);
    if (!f)
        return VDS_EXIT_IO;
    fprintf(f, "seed,open_eta_mean,locked_eta_mean,vds_eta_mean,open_immobilized_fraction,"
               "gain_percent\n");
    for (size_t k = 0; k < nr; ++k) {
        const vds_sim_result *r = &runs[k];
        fprintf(f, "%lu", r->config.seed);
        for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
            if (isfinite(r->stats[d].eta_mean))
                fprintf(f, ",%.10g", r->stats[d].eta_mean);
            else
                fputc(',', f);
        }
        if (isfinite(r->stats[0].immobilized_fraction))
            fprintf(f, ",%.10g", r->stats[0].immobilized_fraction);
        else
            fputc(',', f);
        if (isfinite(r->gain_percent))
            fprintf(f, ",%.10g\n", r->gain_percent);
        else
            fprintf(f, ",\n");
    }
    return cli_close_output("simulate", path, f);
}

int cmd_simulate(int argc, char **argv)
{
    cli_args a;
    cli_vehicle_opt vo = {NULL, NULL};
    const char *terrain_file = NULL, *terrain_preset = NULL, *csv = NULL;
    const char *norm_text = "ratio-sum";
    vds_sim_config cfg = vds_sim_config_default();
    long runs = 1, threads = 0, seed = 1;
    int json = 0, r;
    cli_args_init(&a, "simulate", argc, argv);
    while ((r = cli_next(&a)) > 0) {
        const int v = cli_vehicle_option(&a, &vo);
        if (v < 0)
            return VDS_EXIT_USAGE;
        if (v > 0)
            continue;
        const char *val = NULL;
        if (cli_is(&a, "--help")) {
            fputs(simulate_help, stdout);
            return VDS_EXIT_OK;
        } else if (cli_is(&a, "--json") || cli_is(&a, "--allow-skid")) {
            if (!cli_no_value(&a))
                return VDS_EXIT_USAGE;
            if (cli_is(&a, "--json"))
                json = 1;
            else
                cfg.no_skid = 0;
            continue;
        }
        if (!(val = cli_value(&a)))
            return VDS_EXIT_USAGE;
        if (cli_is(&a, "--terrain"))
            terrain_file = val;
        else if (cli_is(&a, "--terrain-preset"))
            terrain_preset = val;
        else if (cli_is(&a, "--csv"))
            csv = val;
        else if (cli_is(&a, "--norm"))
            norm_text = val;
        else if (cli_is(&a, "--distance")) {
            if (!cli_parse_double("simulate", "--distance", val, 0.0, 1e6, &cfg.distance_m))
                return VDS_EXIT_USAGE;
        } else if (cli_is(&a, "--step")) {
            if (!cli_parse_double("simulate", "--step", val, 0.0, 10.0, &cfg.dx_m))
                return VDS_EXIT_USAGE;
        } else if (cli_is(&a, "--sum")) {
            if (!cli_parse_double("simulate", "--sum", val, 0.0, 1e12, &cfg.norm_target))
                return VDS_EXIT_USAGE;
        } else if (cli_is(&a, "--seed")) {
            if (!cli_parse_int("simulate", "--seed", val, 0, 4294967295L, &seed))
                return VDS_EXIT_USAGE;
        } else if (cli_is(&a, "--runs")) {
            if (!cli_parse_int("simulate", "--runs", val, 1, 100000, &runs))
                return VDS_EXIT_USAGE;
        } else if (cli_is(&a, "--threads")) {
            if (!cli_parse_int("simulate", "--threads", val, 1, 1024, &threads))
                return VDS_EXIT_USAGE;
        } else if (cli_is(&a, "--drivelines")) {
            if (!parse_drivelines(val, &cfg.drivelines))
                return VDS_EXIT_USAGE;
        } else {
            return cli_unknown(&a);
        }
    }
    if (r < 0)
        return VDS_EXIT_USAGE;
    cfg.seed = (unsigned long)seed;
    if (vds_normalization_parse(norm_text, &cfg.norm) != 0 || cfg.norm == VDS_NORM_NONE) {
        fprintf(stderr, "vds simulate: option --norm: value '%s' is not allowed; allowed: "
                        "ratio-sum, mean-speed, power\n", norm_text);
        return VDS_EXIT_USAGE;
    }
    if (isfinite(cfg.norm_target) && cfg.norm == VDS_NORM_POWER) {
        fprintf(stderr, "vds simulate: option --sum: the power normalization uses the open "
                        "driveline's power at each instant; --sum is for ratio-sum and mean-speed\n");
        return VDS_EXIT_USAGE;
    }
    if (cfg.distance_m / cfg.dx_m > 2e7) {
        fprintf(stderr, "vds simulate: --distance / --step = %.3g steps; allowed: at most 2e7\n",
                cfg.distance_m / cfg.dx_m);
        return VDS_EXIT_USAGE;
    }
    if (terrain_file && terrain_preset) {
        fprintf(stderr, "vds simulate: give --terrain or --terrain-preset, not both\n");
        return VDS_EXIT_USAGE;
    }
    vds_vehicle_spec veh;
    int code = cli_load_vehicle("simulate", &vo, &veh);
    if (code != VDS_EXIT_OK)
        return code;
    if (!cfg.no_skid && veh.model.n > 8) {
        fprintf(stderr, "vds simulate: --allow-skid supports at most 8 wheels (the vehicle has %zu)\n",
                veh.model.n);
        return VDS_EXIT_USAGE;
    }
    vds_terrain_spec ter;
    if (terrain_file) {
        char err[VDS_ERRMSG_LEN];
        const vds_read_status st = vds_terrain_read_file(terrain_file, &veh, &ter, err);
        if (st != VDS_READ_OK) {
            fprintf(stderr, "vds simulate: %s\n", err);
            return st == VDS_READ_IO ? VDS_EXIT_IO : VDS_EXIT_INPUT;
        }
    } else if (vds_terrain_preset(terrain_preset ? terrain_preset : "nsl", &ter) != 0) {
        fprintf(stderr, "vds simulate: option --terrain-preset: unknown preset '%s'; allowed: %s\n",
                terrain_preset, vds_terrain_preset_names());
        return VDS_EXIT_USAGE;
    }
    gsl_set_error_handler_off();
    vds_sim_result first;
    vds_mc_summary mc;
    vds_sim_result *all = NULL;
    if (runs == 1) {
        cfg.keep_series = csv != NULL;
        if (vds_simulate(&veh, &ter, &cfg, &first) != 0) {
            fprintf(stderr, "vds simulate: out of memory or invalid course\n");
            return VDS_EXIT_IO;
        }
        if (csv && (code = write_series_csv(csv, &veh, &first)) != VDS_EXIT_OK) {
            vds_sim_result_free(&first);
            return code;
        }
    } else {
        all = calloc((size_t)runs, sizeof *all);
        if (!all || vds_monte_carlo(&veh, &ter, &cfg, (size_t)runs, (int)threads, all, &mc) != 0) {
            free(all);
            fprintf(stderr, "vds simulate: out of memory or invalid course\n");
            return VDS_EXIT_IO;
        }
        first = all[0];
        if (csv && (code = write_runs_csv(csv, all, (size_t)runs)) != VDS_EXIT_OK) {
            free(all);
            return code;
        }
    }
    if (json)
        code = cli_print_json(result_json(&veh, &ter, &first, runs > 1 ? &mc : NULL));
    else
        print_text(&veh, &ter, &first, runs > 1 ? &mc : NULL);
    if (all)
        free(all);
    else
        vds_sim_result_free(&first);
    return code;
}
