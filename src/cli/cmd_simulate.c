/* vds simulate: the 1000 m course, open differentials against locked ratios and the VDS. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_errno.h>

#include "cli_common.h"
#include "commands.h"
#include "outputs.h"
#include "vds/simulate.h"

static const char *const simulate_help =
    "usage: vds simulate [--vehicle FILE | --preset NAME] [--terrain FILE | --terrain-preset nsl]\n"
    "                    [--distance M] [--step M] [--seed S] [--drivelines open,locked,vds]\n"
    "                    [--norm ratio-sum|mean-speed|power] [--sum VALUE] [--allow-skid]\n"
    "                    [--runs N] [--threads T] [--csv FILE] [--json] [--quiet]\n"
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
    "  --allow-skid          let the VDS skid wheels (exact global solve, ~17 ms per step)\n"
    "  --runs N              Monte Carlo over seeds S .. S+N-1 (1 to 100000); default 1\n"
    "  --threads T           threads for --runs (OpenMP); default all cores; results do not\n"
    "                        depend on it\n"
    "  --csv FILE            one run: the series per step; several runs: one row per run\n"
    "  --json                print one JSON object (docs/json-output.md)\n"
    "  --quiet               no progress on the terminal (there is none when stderr is not one)\n"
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
        if (vds_driveline_parse(p, len, &found) != VDS_OK) {
            fprintf(stderr, "vds simulate: option --drivelines: '%.*s' is not allowed; allowed: "
                            "open, locked, equal-slip, vds\n", (int)len, p);
            return 0;
        }
        *mask |= 1u << found;
        if (!comma)
            break;
        p = comma + 1;
    }
    if (!*mask) {
        fprintf(stderr, "vds simulate: option --drivelines: empty; allowed: open, locked, equal-slip, vds\n");
        return 0;
    }
    return 1;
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

int cmd_simulate(int argc, char **argv)
{
    cli_args a;
    cli_vehicle_opt vo = {NULL, NULL};
    const char *csv = NULL, *norm_text = "ratio-sum";
    vds_sim_config cfg = vds_sim_config_default();
    cli_course_opt co = cli_course_defaults(1);
    int json = 0, r, quiet = 0;
    cli_args_init(&a, "simulate", argc, argv);
    while ((r = cli_next(&a)) > 0) {
        const int v = cli_common_option(&a, &vo, simulate_help);
        if (v < 0)
            return VDS_EXIT_USAGE;
        if (v == 2)
            return VDS_EXIT_OK;
        if (v > 0)
            continue;
        const char *val = NULL;
        if (cli_is(&a, "--json") || cli_is(&a, "--allow-skid") || cli_is(&a, "--quiet")) {
            if (!cli_no_value(&a))
                return VDS_EXIT_USAGE;
            if (cli_is(&a, "--json"))
                json = 1;
            else if (cli_is(&a, "--quiet"))
                quiet = 1;
            else
                cfg.no_skid = 0;
            continue;
        }
        if (!(val = cli_value(&a)))
            return VDS_EXIT_USAGE;
        const int course = cli_course_option(&a, val, &co);
        if (course < 0)
            return VDS_EXIT_USAGE;
        if (course > 0)
            continue;
        if (cli_is(&a, "--csv"))
            csv = val;
        else if (cli_is(&a, "--norm"))
            norm_text = val;
        else if (cli_is(&a, "--sum")) {
            if (!cli_parse_double("simulate", "--sum", val, 0.0, 1e12, &cfg.norm_target))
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
    cli_course_to_config(&co, &cfg);
    const long runs = co.runs, threads = co.threads;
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
    if ((code = cli_load_course("simulate", &co, &veh, &ter)) != VDS_EXIT_OK)
        return code;
    gsl_set_error_handler_off();
    out_progress prog = out_progress_start("simulate: Monte Carlo", quiet);
    vds_sim_result first;
    vds_mc_summary mc;
    vds_sim_result *all = NULL;
    if (runs == 1) {
        cfg.keep_series = csv != NULL;
        if (vds_simulate(&veh, &ter, &cfg, &first) != 0) {
            fprintf(stderr, "vds simulate: out of memory or invalid course\n");
            return VDS_EXIT_IO;
        }
        if (csv && (code = out_series_csv(csv, &veh, &first, 0, first.n_points, 1)) != VDS_EXIT_OK) {
            vds_sim_result_free(&first);
            return code;
        }
    } else {
        all = calloc((size_t)runs, sizeof *all);
        if (!all || vds_monte_carlo(&veh, &ter, &cfg, (size_t)runs, (int)threads, all, &mc, out_progress_fn(&prog), &prog) != 0) {
            free(all);
            fprintf(stderr, "vds simulate: out of memory or invalid course\n");
            return VDS_EXIT_IO;
        }
        out_progress_end(&prog);
        first = all[0];
        if (csv && (code = out_runs_csv(csv, all, (size_t)runs)) != VDS_EXIT_OK) {
            free(all);
            return code;
        }
    }
    if (json)
        code = cli_print_json(out_sim_json(&veh, &ter, &first, runs > 1 ? &mc : NULL));
    else
        print_text(&veh, &ter, &first, runs > 1 ? &mc : NULL);
    if (all)
        free(all);
    else
        vds_sim_result_free(&first);
    return code;
}
