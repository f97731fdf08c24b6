#define _POSIX_C_SOURCE 200809L
#include "outputs.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli_common.h"
#include "escape.h"

const char *out_case_name(vds_sweep_case c)
{
    return c == VDS_CASE_I ? "I" : c == VDS_CASE_II ? "II" : "III";
}

void out_csv_number(cli_out *o, double v, int digits)
{
    if (!isfinite(v))
        return; /* an empty cell */
    char buf[48];
    snprintf(buf, sizeof buf, "%.*g", digits, v == 0.0 ? 0.0 : v); /* no "-0" */
    cli_out_puts(o, buf);
}

static void csv_numbers(cli_out *o, const double *v, size_t n, int digits)
{
    for (size_t k = 0; k < n; ++k) {
        cli_out_putc(o, ',');
        out_csv_number(o, v[k], digits);
    }
}

int out_sweep_csv(const char *cmd, const char *path, const vds_study_sweep *sw)
{
    cli_out o;
    if (cli_out_open(&o, cmd, path) != 0)
        return VDS_EXIT_IO;
    cli_out_puts(&o, "p,u1,u2,status,m_H1,m_H2,s1,s2,F1_N,F2_N,s_da,eta_vmp,s_dv\n");
    for (int k = 0; k < sw->points; ++k) {
        const vds_sweep_row *r = &sw->rows[k];
        const double head[3] = {r->p, r->u1, r->u2};
        const double tail[9] = {r->axle[0].m_H, r->axle[1].m_H, r->axle[0].s, r->axle[1].s,
                                r->axle[0].F_x_N, r->axle[1].F_x_N, r->s_da, r->eta_vmp, r->s_dv};
        out_csv_number(&o, head[0], 10);
        csv_numbers(&o, head + 1, 2, 10);
        cli_out_printf(&o, ",%s", vds_status_word(r->status));
        csv_numbers(&o, tail, 9, 10);
        cli_out_putc(&o, '\n');
    }
    return cli_out_close(&o);
}

cJSON *out_sweep_json(const vds_vehicle_spec *spec, const vds_study_sweep *s)
{
    const vds_sweep *sw = &s->sweep;
    const vds_sweep_optimum *opt = &s->optimum;
    const vds_sweep_case which = sw->which;
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "case", out_case_name(which));
    cJSON_AddStringToObject(o, "vehicle", spec->name);
    cJSON_AddNumberToObject(o, "points", (double)s->points);
    cli_json_number(o, "p_min", sw->p_min);
    cli_json_number(o, "p_max", sw->p_max);
    if (which == VDS_CASE_III)
        cli_json_number(o, "ratio_sum", sw->ratio_sum);
    cJSON_AddStringToObject(o, "status", vds_status_word(opt->status));
    if (opt->status == VDS_OK) {
        cJSON *m = cJSON_AddObjectToObject(o, "optimum");
        cli_json_number(m, "u1", opt->u1);
        cli_json_number(m, "u2", opt->u2);
        cli_json_number(m, "eta_vmp", opt->eta_vmp);
        cli_json_number(m, "s_dv", opt->s_dv);
        cli_json_number(m, "s1", opt->s1);
        cli_json_number(m, "s2", opt->s2);
        cJSON_AddBoolToObject(m, "at_bound", opt->at_bound);
    } else {
        cJSON_AddNullToObject(o, "optimum");
    }
    cJSON *z = cJSON_AddArrayToObject(o, "zero_force");
    for (int i = 0; i < s->n_zero; ++i) {
        cJSON *e = cJSON_CreateObject();
        cJSON_AddNumberToObject(e, "axle", s->zero[i].axle);
        cli_json_number(e, "u", s->zero[i].p);
        cli_json_number(e, "u1", s->zero[i].u1);
        cli_json_number(e, "u2", s->zero[i].u2);
        cJSON_AddItemToArray(z, e);
    }
    return o;
}

static void stats_json(cJSON *o, const vds_sim_stats *s, int n_axles)
{
    cJSON_AddNumberToObject(o, "steps", (double)s->steps);
    cli_json_number(o, "immobilized_fraction", s->immobilized_fraction);
    cli_json_number(o, "infeasible_fraction", s->infeasible_fraction);
    cli_json_number(o, "motor_limited_fraction", s->motor_limited_fraction);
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

/* The series CSV: x_m; mu_<wheel>, r_<wheel> per wheel; then per simulated driveline d:
 * d_status, d_eta, d_V_x, d_s_da and d_<q>_<wheel> for q in u, s, F, T, omega. */
enum { PER_DRIVELINE = 4, PER_WHEEL_QUANTITIES = 5 };
static const char *const wheel_quantity[PER_WHEEL_QUANTITIES] = {"u", "s", "F", "T", "omega"};

int out_series_column(const vds_sim_result *r, out_col q, int d, size_t i)
{
    const size_t nw = r->n_wheels;
    if (q == OUT_COL_X)
        return 1;
    if (q == OUT_COL_MU || q == OUT_COL_R)
        return i < nw ? (int)(2 + 2 * i + (q == OUT_COL_R)) : 0;
    if (d < 0 || d >= VDS_N_DRIVELINES || !r->eta[d])
        return 0;
    size_t col = 2 + 2 * nw; /* the first driveline column */
    for (int e = 0; e < d; ++e)
        if (r->eta[e])
            col += PER_DRIVELINE + PER_WHEEL_QUANTITIES * nw;
    if (q <= OUT_COL_S_DA)
        return (int)(col + (size_t)(q - OUT_COL_STATUS));
    if (i >= nw)
        return 0;
    return (int)(col + PER_DRIVELINE + (size_t)(q - OUT_COL_U) * nw + i);
}

/* A header field PREFIX_NAME, quoted as CSV needs. */
static void header_field(cli_out *o, const char *a, const char *b, const char *name)
{
    char field[160];
    snprintf(field, sizeof field, "%s%s%s", a, b, name);
    cli_out_putc(o, ',');
    out_csv_field(o, field);
}

static void series_header(cli_out *o, const vds_vehicle_spec *veh, const vds_sim_result *r)
{
    const size_t nw = r->n_wheels;
    cli_out_puts(o, "x_m");
    for (size_t i = 0; i < nw; ++i) {
        header_field(o, "mu_", "", veh->info[i].name);
        header_field(o, "r_", "", veh->info[i].name);
    }
    for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
        if (!r->eta[d])
            continue;
        const char *dn = vds_driveline_name(d);
        cli_out_printf(o, ",%s_status,%s_eta,%s_V_x,%s_s_da", dn, dn, dn, dn);
        for (size_t k = 0; k < PER_WHEEL_QUANTITIES; ++k) {
            char prefix[40];
            snprintf(prefix, sizeof prefix, "%s_%s_", dn, wheel_quantity[k]);
            for (size_t i = 0; i < nw; ++i)
                header_field(o, prefix, "", veh->info[i].name);
        }
    }
    cli_out_putc(o, '\n');
}

static void series_row(cli_out *o, const vds_vehicle_spec *veh, const vds_sim_result *r, size_t j)
{
    const size_t n = r->n_points, nw = r->n_wheels;
    cli_out_printf(o, "%.6f", (double)j * r->config.dx_m);
    for (size_t i = 0; i < nw; ++i) {
        const double v[2] = {r->terrain.mu_px[i * n + j],
                             veh->model.wheel[i].r0_m * r->terrain.r_factor[i * n + j]};
        csv_numbers(o, v, 2, 8);
    }
    for (int d = 0; d < VDS_N_DRIVELINES; ++d) {
        if (!r->eta[d])
            continue;
        const int ok = r->status[d][j] == 0;
        const unsigned char st = r->status[d][j];
        cli_out_printf(o, ",%s", ok ? "ok" : st < 9 ? vds_status_word((vds_status)st) : "error");
        const double v[3] = {r->eta[d][j], r->V[d][j], r->s_da[d][j]};
        const double *cols[PER_WHEEL_QUANTITIES] = {r->u[d], r->s[d], r->F[d], r->T[d], r->omega[d]};
        if (ok)
            csv_numbers(o, v, 3, 8);
        else
            cli_out_puts(o, ",,,");
        for (size_t k = 0; k < PER_WHEEL_QUANTITIES; ++k)
            for (size_t i = 0; i < nw; ++i) {
                cli_out_putc(o, ',');
                if (ok)
                    out_csv_number(o, cols[k][i * n + j], 8);
            }
    }
    cli_out_putc(o, '\n');
}

int out_series_csv(const char *cmd, const char *path, const vds_vehicle_spec *veh,
                   const vds_sim_result *r, size_t j0, size_t j1, size_t stride)
{
    cli_out o;
    if (cli_out_open(&o, cmd, path) != 0)
        return VDS_EXIT_IO;
    series_header(&o, veh, r);
    if (j1 > r->n_points)
        j1 = r->n_points;
    if (stride < 1)
        stride = 1;
    for (size_t j = j0; j < j1; j += stride)
        series_row(&o, veh, r, j);
    return cli_out_close(&o);
}

int out_runs_csv(const char *cmd, const char *path, const vds_sim_result *runs, size_t nr)
{
    cli_out o;
    if (cli_out_open(&o, cmd, path) != 0)
        return VDS_EXIT_IO;
    static const int cols[] = {VDS_DRIVELINE_OPEN, VDS_DRIVELINE_LOCKED, VDS_DRIVELINE_VDS};
    const size_t nc = sizeof cols / sizeof cols[0];
    cli_out_puts(&o, "seed");
    for (size_t q = 0; q < nc; ++q)
        cli_out_printf(&o, ",%s_eta_mean", vds_driveline_name(cols[q]));
    cli_out_puts(&o, ",open_immobilized_fraction,gain_percent\n");
    for (size_t k = 0; k < nr; ++k) {
        const vds_sim_result *r = &runs[k];
        cli_out_printf(&o, "%lu", r->config.seed);
        for (size_t q = 0; q < nc; ++q) {
            cli_out_putc(&o, ',');
            out_csv_number(&o, r->stats[cols[q]].eta_mean, 10);
        }
        const double tail[2] = {r->stats[VDS_DRIVELINE_OPEN].immobilized_fraction, r->gain_percent};
        csv_numbers(&o, tail, 2, 10);
        cli_out_putc(&o, '\n');
    }
    return cli_out_close(&o);
}

int out_driveline_stuck(const vds_sim_result *r, int d)
{
    return ((r->config.drivelines >> d) & 1u) && r->stats[d].steps > 0 && r->stats[d].mobile == 0;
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
