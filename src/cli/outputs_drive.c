/* The time-domain vehicle's outputs (outputs_drive.h). */
#include "outputs_drive.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli_common.h"
#include "escape.h"
#include "outputs.h"

/* The steady state on uniform soil, per wheel by name. */
static void json_steady(cJSON *o, const vds_vehicle_spec *veh, const vds_drive_steady_state *s)
{
    cJSON_AddBoolToObject(o, "converged", s->converged);
    cli_json_number(o, "t_s", s->t_s);
    cli_json_number(o, "V_m_s", s->V_m_s);
    cli_json_number(o, "yaw_rate_rad_s", s->yaw_rate_rad_s);
    cli_json_number(o, "motor_power_W", s->motor_power_W);
    cli_json_number(o, "circulating_power_W", s->circulating_power_W);
    cJSON *w = cJSON_AddObjectToObject(o, "wheels");
    for (size_t i = 0; i < veh->model.n; ++i) {
        cJSON *e = cJSON_AddObjectToObject(w, veh->info[i].name);
        cli_json_number(e, "s", s->s[i]);
        cli_json_number(e, "F_x_N", s->F_x_N[i]);
        cli_json_number(e, "F_y_N", s->F_y_N[i]);
        cli_json_number(e, "R_z_N", s->R_z_N[i]);
        cli_json_number(e, "T_N_m", s->T_N_m[i]);
        cli_json_number(e, "omega_rad_s", s->omega_rad_s[i]);
    }
}

/* A driveline's own figures under "extra"; the estimator's (names "estimator_...") under
 * "estimator", those of wheel i ("estimator_wheel<i>_...") under estimator.wheels.<name>. */
static void json_extras(cJSON *o, const vds_vehicle_spec *veh, const vds_drive_metrics *m)
{
    cJSON *x = cJSON_AddObjectToObject(o, "extra"), *est = NULL, *wheels = NULL;
    static const char pre[] = "estimator_", wpre[] = "estimator_wheel";
    for (size_t k = 0; k < m->n_extras; ++k) {
        const char *name = m->extra[k].name;
        if (strncmp(name, pre, sizeof pre - 1) != 0) {
            cli_json_number(x, name, m->extra[k].value);
            continue;
        }
        if (!est)
            est = cJSON_AddObjectToObject(o, "estimator");
        char *end;
        const unsigned long i = strncmp(name, wpre, sizeof wpre - 1) == 0
                                    ? strtoul(name + sizeof wpre - 1, &end, 10) : 0;
        if (strncmp(name, wpre, sizeof wpre - 1) != 0 || i >= veh->model.n || *end != '_') {
            cli_json_number(est, name + sizeof pre - 1, m->extra[k].value);
            continue;
        }
        if (!wheels)
            wheels = cJSON_AddObjectToObject(est, "wheels");
        cJSON *w = cJSON_GetObjectItemCaseSensitive(wheels, veh->info[i].name);
        if (!w)
            w = cJSON_AddObjectToObject(wheels, veh->info[i].name);
        cli_json_number(w, end + 1, m->extra[k].value);
    }
}

void out_drive_metrics_json(cJSON *o, const vds_vehicle_spec *veh, const vds_drive_metrics *m,
                            int with_steady)
{
    cJSON_AddStringToObject(o, "status", vds_status_word(m->status));
    cJSON_AddBoolToObject(o, "completed", m->completed);
    cJSON_AddBoolToObject(o, "ended_stuck", m->ended_stuck);
    const struct {
        const char *key;
        double v;
    } f[] = {
        {"distance_m", m->distance_m},
        {"time_s", m->time_s},
        {"V_mean_m_s", m->V_mean_m_s},
        {"eta_mean", m->eta_mean},
        {"energy_Wh_per_km", m->energy_Wh_per_km},
        {"motor_power_mean_W", m->motor_power_mean_W},
        {"slip_power_loss_mean_W", m->slip_power_loss_mean_W},
        {"lateral_power_loss_mean_W", m->lateral_power_loss_mean_W},
        {"circulating_power_mean_W", m->circulating_power_mean_W},
        {"brake_power_loss_mean_W", m->brake_power_loss_mean_W},
        {"differential_power_loss_mean_W", m->differential_power_loss_mean_W},
        {"resistance_power_mean_W", m->resistance_power_mean_W},
        {"kinetic_energy_change_J", m->kinetic_energy_change_J},
        {"energy_balance_error", m->energy_balance_error},
        {"stuck_events", (double)m->stuck_events},
        {"path_rms_m", m->path_rms_m},
        {"path_max_m", m->path_max_m},
        {"V_steady_m_s", m->V_steady_m_s},
        {"steps", (double)m->steps},
        {"differential_unresolved", (double)m->differential_unresolved},
        {"terrain_beyond_grid", (double)m->terrain_beyond_grid},
    };
    for (size_t k = 0; k < sizeof f / sizeof f[0]; ++k)
        cli_json_number(o, f[k].key, f[k].v);
    cJSON_AddBoolToObject(o, "steady_converged", m->steady_converged);
    if (with_steady)
        json_steady(cJSON_AddObjectToObject(o, "steady"), veh, &m->steady);
    json_extras(o, veh, m);
}

int out_drive_series_csv(const char *cmd, const char *path, const vds_vehicle_spec *veh,
                         vds_drive_mode mode, const vds_drive_series *series, unsigned mask)
{
    cli_out f;
    if (cli_out_open(&f, cmd, path) != 0)
        return VDS_EXIT_IO;
    const size_t nc = vds_drive_series_columns(veh->model.n);
    cli_out_puts(&f, "driveline,mode");
    for (size_t j = 0; j < nc; ++j) {
        char name[96];
        vds_drive_series_column_name(veh, j, name, sizeof name);
        cli_out_putc(&f, ',');
        out_csv_field(&f, name); /* wheel names come from the vehicle file */
    }
    cli_out_putc(&f, '\n');
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    for (size_t k = 0; k < n; ++k) {
        const vds_drive_series *s = &series[k];
        if (!((mask >> k) & 1u))
            continue;
        for (size_t r = 0; r < s->n_rows; ++r) {
            cli_out_printf(&f, "%s,%s", all[k]->name, vds_drive_mode_name(mode));
            for (size_t j = 0; j < nc; ++j) { /* empty when not finite, never "-0" */
                cli_out_putc(&f, ',');
                out_csv_number(&f, s->data[r * nc + j], 9);
            }
            cli_out_putc(&f, '\n');
        }
    }
    return cli_out_close(&f);
}

int out_drive_series_column(const vds_vehicle_spec *veh, int wheel, const char *what)
{
    const size_t n_global = vds_drive_series_columns(0);
    const size_t per_wheel = vds_drive_series_columns(1) - n_global;
    if (wheel >= (int)veh->model.n)
        return 0;
    const size_t j0 = wheel < 0 ? 0 : n_global + (size_t)wheel * per_wheel;
    const size_t j1 = wheel < 0 ? n_global : j0 + per_wheel;
    char want[160];
    if (wheel < 0)
        snprintf(want, sizeof want, "%s", what);
    else
        snprintf(want, sizeof want, "%s_%s", veh->info[wheel].name, what);
    for (size_t j = j0; j < j1; ++j) { /* the exact name: a wheel's name may hold anything */
        char name[160];
        vds_drive_series_column_name(veh, j, name, sizeof name);
        if (strcmp(name, want) == 0)
            return (int)j + 3;
    }
    return 0;
}

/* ---- the report's time-domain part ----------------------------------------------------------- */

/* 100 (a / b - 1), NAN unless both are finite and b > 0. */
static double change_percent(double a, double b)
{
    return isfinite(a) && b > 0.0 ? 100.0 * (a / b - 1.0) : NAN;
}

int out_study_drive_csv(const char *cmd, const char *path, const vds_study_drive *d)
{
    cli_out f;
    if (cli_out_open(&f, cmd, path) != 0)
        return VDS_EXIT_IO;
    cli_out_puts(&f, "place,terrain,course,mode,driveline,status,completed,distance_m,time_s,"
                     "V_mean_m_s,eta_mean,energy_Wh_per_km,slip_power_loss_mean_W,"
                     "lateral_power_loss_mean_W,circulating_power_mean_W,stuck_events,path_rms_m,"
                     "energy_balance_error,V_change_vs_locked_percent,"
                     "energy_change_vs_locked_percent\n");
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    const int locked = vds_driveline_index("locked");
    for (size_t p = 0; p < d->n_places; ++p)
        for (size_t m = 0; m < VDS_STUDY_DRIVE_N_MODES; ++m) {
            const vds_study_drive_place *pl = &d->place[p];
            const vds_study_drive_mode *md = &pl->mode[m];
            const vds_drive_metrics *ref = locked >= 0 ? &md->metrics[locked] : NULL;
            for (size_t k = 0; k < n && k < d->n_drivelines; ++k) {
                const vds_drive_metrics *x = &md->metrics[k];
                const int ok = x->status == VDS_OK;
                cli_out_printf(&f, "%s,", pl->key);
                out_csv_field(&f, pl->terrain); /* from an input file */
                cli_out_printf(&f, ",%s,%s,%s,%s,%d", pl->course,
                               vds_drive_mode_name(md->config.mode), all[k]->name,
                               vds_status_word(x->status), x->completed);
                const double v[] = {
                    x->distance_m, x->time_s, x->V_mean_m_s, x->eta_mean, x->energy_Wh_per_km,
                    x->slip_power_loss_mean_W, x->lateral_power_loss_mean_W,
                    x->circulating_power_mean_W, (double)x->stuck_events, x->path_rms_m,
                    x->energy_balance_error,
                    ref && ref->status == VDS_OK ? change_percent(x->V_mean_m_s, ref->V_mean_m_s) : NAN,
                    ref && ref->status == VDS_OK
                        ? change_percent(x->energy_Wh_per_km, ref->energy_Wh_per_km) : NAN};
                for (size_t j = 0; j < sizeof v / sizeof v[0]; ++j) {
                    cli_out_putc(&f, ',');
                    if (ok)
                        out_csv_number(&f, v[j], 9);
                }
                cli_out_putc(&f, '\n');
            }
        }
    return cli_out_close(&f);
}

static cJSON *mode_json(const vds_study_drive *d, const vds_study_drive_mode *md)
{
    cJSON *o = cJSON_CreateObject();
    cJSON_AddStringToObject(o, "holds_equal", md->holds_equal);
    const vds_drive_config *k = &md->config;
    cli_json_number(o, "omega0_rad_s",
                    k->mode == VDS_DRIVE_FIXED_OMEGA0 ? d->vehicle.model.omega0_rad_s : NAN);
    cli_json_number(o, "speed_m_s", k->mode == VDS_DRIVE_SPEED ? k->speed_m_s : NAN);
    cli_json_number(o, "power_W", k->mode == VDS_DRIVE_POWER ? k->power_W : NAN);
    cJSON *dl = cJSON_AddObjectToObject(o, "drivelines");
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    for (size_t j = 0; j < n && j < d->n_drivelines; ++j) {
        cJSON *e = cJSON_AddObjectToObject(dl, all[j]->name);
        out_drive_metrics_json(e, &d->vehicle, &md->metrics[j], 0);
        if (md->message[j][0])
            cJSON_AddStringToObject(e, "message", md->message[j]);
    }
    return o;
}

cJSON *out_study_drive_json(const vds_study_drive *d)
{
    const vds_study_drive_config *c = &d->config;
    cJSON *o = cJSON_CreateObject();
    cJSON_AddBoolToObject(o, "enabled", c->enabled);
    cJSON_AddBoolToObject(o, "available", d->available);
    if (!d->available) {
        if (c->enabled)
            cJSON_AddStringToObject(o, "why", d->why);
        return o;
    }
    cJSON_AddStringToObject(o, "vehicle", d->vehicle.name);
    cJSON *filled = cJSON_AddArrayToObject(o, "dynamics_reference_values");
    for (size_t k = 0; k < VDS_STUDY_DRIVE_N_DYNAMICS; ++k)
        if ((d->filled >> k) & 1u)
            cJSON_AddItemToArray(filled, cJSON_CreateString(vds_study_drive_dynamics_field(k)));
    cJSON_AddBoolToObject(o, "motor_limits", d->motor_limited);
    cli_json_number(o, "distance_m", c->distance_m);
    cli_json_number(o, "dt_s", c->dt_s);
    cli_json_number(o, "seed", (double)c->seed);
    cli_json_number(o, "speed_m_s", c->speed_m_s);
    cli_json_number(o, "power_W", c->power_W);
    cli_json_number(o, "circle_radius_m", c->circle_radius_m);
    cli_json_number(o, "series_every_s", c->series_every_s);
    cli_json_number(o, "V_a_star_m_s", d->V_a_star_m_s);
    cli_json_number(o, "vds_latency_ms",
                    d->n_places ? 1e3 * d->place[0].mode[0].config.params.latency_s : NAN);
    cJSON_AddStringToObject(o, "figure_mode", vds_drive_mode_name(c->figure_mode));
    cJSON *fd = cJSON_AddArrayToObject(o, "figure_drivelines");
    size_t n;
    const vds_driveline *const *all = vds_drivelines(&n);
    for (size_t k = 0; k < n; ++k)
        if ((c->figure_drivelines >> k) & 1u)
            cJSON_AddItemToArray(fd, cJSON_CreateString(all[k]->name));
    cJSON *places = cJSON_AddObjectToObject(o, "places");
    for (size_t p = 0; p < d->n_places; ++p) {
        const vds_study_drive_place *pl = &d->place[p];
        cJSON *e = cJSON_AddObjectToObject(places, pl->key);
        cJSON_AddStringToObject(e, "terrain", pl->terrain);
        cJSON_AddBoolToObject(e, "own_terrain", pl->own_terrain);
        cJSON_AddStringToObject(e, "course", pl->course);
        cJSON *modes = cJSON_AddObjectToObject(e, "modes");
        for (size_t m = 0; m < VDS_STUDY_DRIVE_N_MODES; ++m)
            cJSON_AddItemToObject(modes, vds_drive_mode_name(pl->mode[m].config.mode),
                                  mode_json(d, &pl->mode[m]));
    }
    return o;
}
