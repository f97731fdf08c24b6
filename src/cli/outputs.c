#define _POSIX_C_SOURCE 200809L
#include "outputs.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli_common.h"

const char *out_case_name(vds_sweep_case c)
{
    return c == VDS_CASE_I ? "I" : c == VDS_CASE_II ? "II" : "III";
}

int out_sweep_csv(const char *path, const vds_vehicle_spec *spec, const vds_sweep *sw, int points)
{
    FILE *f = cli_open_output("output", path);
    if (!f)
        return VDS_EXIT_IO;
    fprintf(f, "p,u1,u2,status,m_H1,m_H2,s1,s2,F1_N,F2_N,s_da,eta_vmp,s_dv\n");
    for (int k = 0; k < points; ++k) {
        const double p = vds_sweep_grid_point(sw, k, points);
        double u1, u2;
        vds_sweep_axle_ratios(sw, spec->model.u_fd, p, &u1, &u2);
        vds_state st;
        const vds_status s = vds_sweep_evaluate(spec, sw, p, &st);
        const vds_axle_values a1 = vds_axle_summary(spec, &st, 1);
        const vds_axle_values a2 = vds_axle_summary(spec, &st, 2);
        if (s == VDS_OK)
            fprintf(f, "%.10g,%.10g,%.10g,%s,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n",
                    p, u1, u2, vds_status_word(s), a1.m_H, a2.m_H, a1.s, a2.s, a1.F_x_N, a2.F_x_N,
                    st.s_da, st.eta_vmp, st.s_dv);
        else
            fprintf(f, "%.10g,%.10g,%.10g,%s,%.10g,%.10g,,,,,,,\n", p, u1, u2, vds_status_word(s),
                    a1.m_H, a2.m_H);
    }
    return cli_close_output("output", path, f);
}

cJSON *out_sweep_json(const vds_vehicle_spec *spec, const vds_sweep *sw, int np,
                      const vds_sweep_optimum *opt_in, const vds_zero_force *zf, int nz)
{
    const vds_sweep_optimum opt = *opt_in;
    const vds_sweep_case which = sw->which;
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "case", out_case_name(which));
    cJSON_AddStringToObject(o, "vehicle", spec->name);
    cJSON_AddNumberToObject(o, "points", (double)np);
    cli_json_number(o, "p_min", sw->p_min);
    cli_json_number(o, "p_max", sw->p_max);
    if (which == VDS_CASE_III)
        cli_json_number(o, "ratio_sum", sw->ratio_sum);
    cJSON_AddStringToObject(o, "status", vds_status_word(opt.status));
    if (opt.status == VDS_OK) {
        cJSON *m = cJSON_AddObjectToObject(o, "optimum");
        cli_json_number(m, "u1", opt.u1);
        cli_json_number(m, "u2", opt.u2);
        cli_json_number(m, "eta_vmp", opt.eta_vmp);
        cli_json_number(m, "s_dv", opt.s_dv);
        cli_json_number(m, "s1", opt.s1);
        cli_json_number(m, "s2", opt.s2);
        cJSON_AddBoolToObject(m, "at_bound", opt.at_bound);
    } else {
        cJSON_AddNullToObject(o, "optimum");
    }
    cJSON *z = cJSON_AddArrayToObject(o, "zero_force");
    for (int i = 0; i < nz; ++i) {
        cJSON *e = cJSON_CreateObject();
        cJSON_AddNumberToObject(e, "axle", zf[i].axle);
        cli_json_number(e, "u", zf[i].p);
        cli_json_number(e, "u1", zf[i].u1);
        cli_json_number(e, "u2", zf[i].u2);
        cJSON_AddItemToArray(z, e);
    }
    return o;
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

cJSON *out_sim_json(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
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

int out_series_csv(const char *path, const vds_vehicle_spec *veh, const vds_sim_result *r,
                   size_t j0, size_t j1, size_t stride)
{
    FILE *f = cli_open_output("output", path);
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
        fprintf(f, ",%s_status,%s_eta,%s_V_x,%s_s_da", dn, dn, dn, dn);
        for (size_t k = 0; k < 5; ++k)
            for (size_t i = 0; i < nw; ++i)
                fprintf(f, ",%s_%s_%s", dn, q[k], veh->info[i].name);
    }
    fputc('\n', f);
    if (j1 > n)
        j1 = n;
    if (stride < 1)
        stride = 1;
    for (size_t j = j0; j < j1; j += stride) {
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
                fprintf(f, ",%.8g,%.8g,%.8g", r->eta[d][j], r->V[d][j], r->s_da[d][j]);
            else
                fprintf(f, ",,,");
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
    return cli_close_output("output", path, f);
}

int out_runs_csv(const char *path, const vds_sim_result *runs, size_t nr)
{
    FILE *f = cli_open_output("output", path);
    if (!f)
        return VDS_EXIT_IO;
    static const int cols[] = {VDS_DRIVELINE_OPEN, VDS_DRIVELINE_LOCKED, VDS_DRIVELINE_VDS};
    fprintf(f, "seed,open_eta_mean,locked_eta_mean,vds_eta_mean,open_immobilized_fraction,"
               "gain_percent\n");
    for (size_t k = 0; k < nr; ++k) {
        const vds_sim_result *r = &runs[k];
        fprintf(f, "%lu", r->config.seed);
        for (size_t q = 0; q < 3; ++q) {
            const int d = cols[q];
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
    return cli_close_output("output", path, f);
}

out_progress out_progress_start(const char *label, int quiet)
{
    out_progress p = {!quiet && isatty(STDERR_FILENO), label};
    return p;
}

static void progress_cb(size_t done, size_t total, void *ctx)
{
    const out_progress *p = ctx;
    fprintf(stderr, "\r%s: %zu/%zu runs", p->label, done, total);
    fflush(stderr);
}

vds_progress_fn out_progress_fn(const out_progress *p) { return p->enabled ? progress_cb : NULL; }

void out_progress_step(const out_progress *p, const char *what)
{
    if (p->enabled) {
        fprintf(stderr, "%s: %s\n", p->label, what);
        fflush(stderr);
    }
}

void out_progress_end(const out_progress *p)
{
    if (p->enabled)
        fputc('\n', stderr);
}
