#define _POSIX_C_SOURCE 200809L
#include "outputs.h"

#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli_common.h"
#include "escape.h"
#include "vds/fair.h"

cJSON *out_json_object(void)
{
    cJSON *o = cJSON_CreateObject();
    if (o)
        cJSON_AddNumberToObject(o, "schema_version", OUT_SCHEMA_VERSION);
    return o;
}

const char *out_case_name(vds_sweep_case c)
{
    return c == VDS_CASE_I ? "I" : c == VDS_CASE_II ? "II" : "III";
}

const char *out_axle_label(int a, int n_axles, char *buf, size_t cap)
{
    if (n_axles <= 2 && (a == 1 || a == 2))
        snprintf(buf, cap, "%s axle", a == 1 ? "front" : "rear");
    else
        snprintf(buf, cap, "axle %d", a);
    return buf;
}

int out_axle_has_pair(const vds_vehicle_spec *veh, int a)
{
    return vds_vehicle_wheel_at(veh, a, VDS_SIDE_LEFT) >= 0 &&
           vds_vehicle_wheel_at(veh, a, VDS_SIDE_RIGHT) >= 0;
}

int out_has_eq31_geometry(const vds_vehicle_spec *veh)
{
    const vds_geometry *g = &veh->geometry;
    return g->tread_m > 0.0 && g->wheelbase_m > 0.0 && g->cornering_stiffness_N_rad > 0.0;
}

out_quoted out_quote(const char *text)
{
    out_quoted q;
    const size_t n = strlen(text);
    if (n > 80)
        snprintf(q.s, sizeof q.s, "'%.60s...' (%zu characters)", text, n);
    else
        snprintf(q.s, sizeof q.s, "'%s'", text);
    for (char *p = q.s; *p; ++p)
        if ((unsigned char)*p < 0x20 || *p == 0x7f)
            *p = '?';
    return q;
}

const char *out_axles_text(unsigned axles, char *buf, size_t cap)
{
    char list[128];
    vds_axle_list(axles, list, sizeof list);
    if (!axles)
        snprintf(buf, cap, "no axle");
    else
        snprintf(buf, cap, "%s %s", (axles & (axles - 1)) ? "axles" : "axle", list);
    return buf;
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

/* ---- sweeps ---------------------------------------------------------------------------------- */

enum { SWEEP_HEAD = 4, SWEEP_PER_AXLE = 4, SWEEP_PER_GROUP = 3 };

int out_sweep_column(const vds_study_sweep *sw, int q, int a)
{
    if (q >= 0 && q < SWEEP_PER_AXLE)
        return a >= 1 && a <= sw->n_axles ? SWEEP_HEAD + SWEEP_PER_AXLE * (a - 1) + q + 1 : 0;
    if (q >= SWEEP_PER_AXLE && q < SWEEP_PER_AXLE + 3)
        return SWEEP_HEAD + SWEEP_PER_AXLE * sw->n_axles + 2 * SWEEP_PER_GROUP +
               (q - SWEEP_PER_AXLE) + 1;
    return 0;
}

int out_sweep_group_column(const vds_study_sweep *sw, int q, int g)
{
    if (q < 1 || q > 3 || g < 1 || g > 2)
        return 0;
    return SWEEP_HEAD + SWEEP_PER_AXLE * sw->n_axles + SWEEP_PER_GROUP * (g - 1) + q;
}

int out_sweep_csv(const char *cmd, const char *path, const vds_study_sweep *sw)
{
    cli_out o;
    if (cli_out_open(&o, cmd, path) != 0)
        return VDS_EXIT_IO;
    cli_out_puts(&o, "p,u1,u2,status");
    for (int a = 1; a <= sw->n_axles; ++a)
        cli_out_printf(&o, ",u_axle%d,m_H_axle%d,s_axle%d,F_axle%d_N", a, a, a, a);
    cli_out_puts(&o, ",m_H_group1,s_group1,F_group1_N,m_H_group2,s_group2,F_group2_N"
                     ",s_da,eta_vmp,s_dv\n");
    for (int k = 0; k < sw->points; ++k) {
        const vds_sweep_row *r = &sw->rows[k];
        const double head[3] = {r->p, r->u1, r->u2};
        out_csv_number(&o, head[0], 10);
        csv_numbers(&o, head + 1, 2, 10);
        cli_out_printf(&o, ",%s", vds_status_word(r->status));
        for (int a = 0; a < sw->n_axles; ++a) {
            const double v[4] = {r->u_axle[a], r->axle[a].m_H, r->axle[a].s, r->axle[a].F_x_N};
            csv_numbers(&o, v, 4, 10);
        }
        for (int g = 0; g < 2; ++g) {
            const double v[3] = {r->group[g].m_H, r->group[g].s, r->group[g].F_x_N};
            csv_numbers(&o, v, 3, 10);
        }
        const double tail[3] = {r->s_da, r->eta_vmp, r->s_dv};
        csv_numbers(&o, tail, 3, 10);
        cli_out_putc(&o, '\n');
    }
    return cli_out_close(&o);
}

static cJSON *axle_array(unsigned axles)
{
    cJSON *a = cJSON_CreateArray();
    for (int k = 1; k <= VDS_MAX_AXLES; ++k)
        if ((axles >> (k - 1)) & 1u)
            cJSON_AddItemToArray(a, cJSON_CreateNumber(k));
    return a;
}

cJSON *out_sweep_json(const vds_vehicle_spec *spec, const vds_study_sweep *s)
{
    const vds_sweep *sw = &s->sweep;
    const vds_sweep_optimum *opt = &s->optimum;
    const vds_sweep_case which = sw->which;
    cJSON *o = out_json_object();
    cJSON_AddStringToObject(o, "case", out_case_name(which));
    cJSON_AddStringToObject(o, "vehicle", spec->name);
    cJSON_AddNumberToObject(o, "points", (double)s->points);
    cli_json_number(o, "p_min", sw->p_min);
    cli_json_number(o, "p_max", sw->p_max);
    if (which == VDS_CASE_III)
        cli_json_number(o, "ratio_sum", sw->ratio_sum);
    cJSON *g = cJSON_AddObjectToObject(o, "axle_groups");
    cJSON_AddItemToObject(g, "u1", axle_array(sw->group[0]));
    cJSON_AddItemToObject(g, "u2", axle_array(sw->group[1]));
    cJSON_AddItemToObject(g, "held_at_u_fd", axle_array(s->held));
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
        cJSON_AddNumberToObject(e, "group", s->zero[i].group);
        cJSON_AddItemToObject(e, "axles", axle_array(sw->group[s->zero[i].group - 1]));
        cli_json_number(e, "u", s->zero[i].p);
        cli_json_number(e, "u1", s->zero[i].u1);
        cli_json_number(e, "u2", s->zero[i].u2);
        cJSON_AddItemToArray(z, e);
    }
    return o;
}

/* ---- the course -------------------------------------------------------------------------------- */

static void stats_json(cJSON *o, const vds_sim_stats *s, int n_axles)
{
    cJSON_AddNumberToObject(o, "steps", (double)s->steps);
    cJSON_AddNumberToObject(o, "mobile_steps", (double)s->mobile);
    cli_json_number(o, "immobilized_fraction", s->immobilized_fraction);
    cli_json_number(o, "infeasible_fraction", s->infeasible_fraction);
    cli_json_number(o, "motor_limited_fraction", s->motor_limited_fraction);
    cli_json_number(o, "limit_active_fraction", s->limit_active_fraction);
    cli_json_number(o, "braking_fraction", s->braking_fraction);
    cli_json_number(o, "eta_mean", s->eta_mean);
    cli_json_number(o, "eta_std", s->eta_std);
    cli_json_number(o, "eta_min", s->eta_min);
    cli_json_number(o, "eta_max", s->eta_max);
    cli_json_number(o, "V_mean_m_s", s->V_mean);
    cli_json_number(o, "V_std_m_s", s->V_std);
    cli_json_number(o, "V_min_m_s", s->V_min);
    cli_json_number(o, "V_max_m_s", s->V_max);
    cli_json_number(o, "V_time_mean_m_s", s->V_time_mean);
    cli_json_number(o, "power_mean_W", s->power_mean_W);
    cli_json_number(o, "slip_power_loss_mean_W", s->slip_power_loss_mean_W);
    cli_json_number(o, "tractive_efficiency_mean", s->tractive_efficiency_mean);
    cJSON *a = cJSON_AddArrayToObject(o, "dF_LR_max_per_axle_N");
    for (int k = 0; k < n_axles; ++k)
        cJSON_AddItemToArray(a, cli_json_value(s->dF_LR_max_N[k]));
    cli_json_number(o, "dF_LR_max_N", s->dF_LR_max_all_N);
    cli_json_number(o, "yaw_moment_max_N_m", s->yaw_moment_max_N_m);
    cli_json_number(o, "alpha_max_deg", s->alpha_max_deg);
    cli_json_number(o, "alpha_yaw_deg", s->alpha_yaw_deg);
}

const vds_sim_gain *out_gain(const vds_sim_result *r, int base)
{
    switch (base) {
    case VDS_DRIVELINE_OPEN: return &r->over_open;
    case VDS_DRIVELINE_LOCKED: return &r->over_locked;
    case VDS_DRIVELINE_EQUAL_SLIP: return &r->over_equal_slip;
    default: return NULL;
    }
}

const char *out_held_equal(const vds_sim_result *r, const vds_vehicle_spec *veh, int base,
                           char *buf, size_t cap)
{
    return vds_fair_held_equal(r->config.norm, r->config.norm_target, base, veh->model.n,
                               veh->model.u_fd, buf, cap);
}

static const int gain_bases[3] = {VDS_DRIVELINE_OPEN, VDS_DRIVELINE_LOCKED,
                                  VDS_DRIVELINE_EQUAL_SLIP};
static const char *const gain_keys[3] = {"over_open", "over_locked", "over_equal_slip"};
static const char *const gain_percent_keys[3] = {
    "gain_over_open_percent", "gain_over_locked_percent", "gain_over_equal_slip_percent"};

static void gains_json(cJSON *o, const vds_vehicle_spec *veh, const vds_sim_result *r)
{
    for (int k = 0; k < 3; ++k)
        cli_json_number(o, gain_percent_keys[k], out_gain(r, gain_bases[k])->gain_percent);
    cJSON *g = cJSON_AddObjectToObject(o, "gains");
    for (int k = 0; k < 3; ++k) {
        const vds_sim_gain *x = out_gain(r, gain_bases[k]);
        cJSON *e = cJSON_AddObjectToObject(g, gain_keys[k]);
        cJSON_AddNumberToObject(e, "steps", (double)x->steps);
        cli_json_number(e, "eta_base_mean", x->eta_base);
        cli_json_number(e, "eta_vds_mean", x->eta);
        cli_json_number(e, "gain_percent", x->gain_percent);
        cli_json_number(e, "gain_V_percent", x->gain_V_percent);
        char held[320];
        cJSON_AddStringToObject(e, "held_equal", out_held_equal(r, veh, gain_bases[k], held,
                                                                sizeof held));
    }
}

static cJSON *interval_json(const vds_mc_interval *x)
{
    cJSON *e = cJSON_CreateObject();
    cJSON_AddNumberToObject(e, "runs", (double)x->n);
    cli_json_number(e, "mean", x->mean);
    cli_json_number(e, "std", x->std);
    cli_json_number(e, "ci95_lo", x->ci95_lo);
    cli_json_number(e, "ci95_hi", x->ci95_hi);
    return e;
}

cJSON *out_sim_json(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                    const vds_sim_result *r, const vds_mc_summary *mc, const vds_warnings *w)
{
    const vds_sim_config *c = &r->config;
    cJSON *o = out_json_object();
    cJSON_AddStringToObject(o, "vehicle", veh->name);
    cJSON_AddStringToObject(o, "terrain", ter->name);
    cJSON_AddNumberToObject(o, "seed", (double)c->seed);
    cli_json_number(o, "distance_m", c->distance_m);
    cli_json_number(o, "step_m", c->dx_m);
    cJSON_AddNumberToObject(o, "steps", (double)r->n_points);
    cJSON_AddStringToObject(o, "normalization", vds_normalization_name(c->norm));
    cli_json_number(o, "normalization_target", c->norm == VDS_NORM_POWER ? NAN : c->norm_target);
    cJSON_AddBoolToObject(o, "no_skid", c->no_skid);
    cli_json_number(o, "omega_0_rad_s", veh->model.omega0_rad_s);
    cli_json_number(o, "V_a_star_m_s", veh->model.omega0_rad_s * vds_rolling_radius_base(&veh->model));
    gains_json(o, veh, r);
    cJSON *dl = cJSON_AddObjectToObject(o, "drivelines");
    for (int d = 0; d < VDS_N_DRIVELINES; ++d)
        if (r->stats[d].steps > 0)
            stats_json(cJSON_AddObjectToObject(dl, vds_driveline_name(d)), &r->stats[d], r->n_axles);
    if (mc) {
        cJSON *m = cJSON_AddObjectToObject(o, "monte_carlo");
        cJSON_AddNumberToObject(m, "runs", (double)mc->runs);
        cJSON_AddNumberToObject(m, "seed_first", (double)c->seed);
        cJSON_AddItemToObject(m, "gain_over_open_percent", interval_json(&mc->gain_over_open));
        cJSON_AddItemToObject(m, "gain_over_locked_percent", interval_json(&mc->gain_over_locked));
        cJSON_AddItemToObject(m, "gain_over_equal_slip_percent",
                              interval_json(&mc->gain_over_equal_slip));
        cJSON *em = cJSON_AddObjectToObject(m, "eta_mean");
        for (int d = 0; d < VDS_N_DRIVELINES; ++d)
            if (r->stats[d].steps > 0)
                cli_json_number(em, vds_driveline_name(d), mc->eta_mean[d]);
    }
    if (w)
        out_warnings_json(o, w);
    return o;
}

int out_runs_csv(const char *cmd, const char *path, const vds_sim_result *runs, size_t nr)
{
    cli_out o;
    if (cli_out_open(&o, cmd, path) != 0)
        return VDS_EXIT_IO;
    const vds_sim_result *first = &runs[0];
    cli_out_puts(&o, "seed");
    for (int d = 0; d < VDS_N_DRIVELINES; ++d)
        if (first->stats[d].steps > 0) {
            const char *dn = vds_driveline_name(d);
            cli_out_printf(&o, ",%s_eta_mean,%s_immobilized_fraction,%s_motor_limited_fraction",
                           dn, dn, dn);
        }
    cli_out_printf(&o, ",%s,%s,%s,normalization\n", gain_percent_keys[0], gain_percent_keys[1],
                   gain_percent_keys[2]);
    for (size_t k = 0; k < nr; ++k) {
        const vds_sim_result *r = &runs[k];
        cli_out_printf(&o, "%lu", r->config.seed);
        for (int d = 0; d < VDS_N_DRIVELINES; ++d)
            if (first->stats[d].steps > 0) {
                const double v[3] = {r->stats[d].eta_mean, r->stats[d].immobilized_fraction,
                                     r->stats[d].motor_limited_fraction};
                csv_numbers(&o, v, 3, 10);
            }
        const double g[3] = {r->over_open.gain_percent, r->over_locked.gain_percent,
                             r->over_equal_slip.gain_percent};
        csv_numbers(&o, g, 3, 10);
        cli_out_printf(&o, ",%s\n", vds_normalization_name(r->config.norm));
    }
    return cli_out_close(&o);
}

/* ---- warnings -------------------------------------------------------------------------------- */

void out_warnings_json(cJSON *o, const vds_warnings *w)
{
    cJSON *a = cJSON_AddArrayToObject(o, "warnings");
    for (size_t k = 0; w && k < w->n; ++k) {
        cJSON *e = cJSON_CreateObject();
        cJSON_AddStringToObject(e, "code", w->w[k].code);
        cJSON_AddStringToObject(e, "message", w->w[k].message);
        cJSON_AddItemToArray(a, e);
    }
    if (w && w->dropped) {
        cJSON *e = cJSON_CreateObject();
        cJSON_AddStringToObject(e, "code", "more_warnings");
        char msg[96];
        snprintf(msg, sizeof msg, "%zu more warnings were not kept", w->dropped);
        cJSON_AddStringToObject(e, "message", msg);
        cJSON_AddItemToArray(a, e);
    }
}

void out_warnings_print(const char *cmd, const vds_warnings *w)
{
    for (size_t k = 0; w && k < w->n; ++k) {
        if (strcmp(w->w[k].code, "cannot_move") == 0)
            continue; /* the command's exit-3 message says it */
        char msg[VDS_WARNING_LEN];
        snprintf(msg, sizeof msg, "%s", w->w[k].message);
        for (char *p = msg; *p; ++p)
            if ((unsigned char)*p < 0x20 || *p == 0x7f)
                *p = '?';
        fprintf(stderr, "vds %s: warning: %s\n", cmd, msg);
    }
    if (w && w->dropped)
        fprintf(stderr, "vds %s: warning: %zu more warnings were not kept\n", cmd, w->dropped);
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
