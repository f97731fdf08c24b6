/* The time-domain part of the study (study_drive.h): the vehicle as vds drive takes it, the
 * places, and every (place, mode, driveline) run as an OpenMP task. */
#include "vds/study_drive.h"

#include <math.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const vds_drive_mode modes[VDS_STUDY_DRIVE_N_MODES] = {
    VDS_DRIVE_FIXED_OMEGA0, VDS_DRIVE_SPEED, VDS_DRIVE_POWER};

vds_drive_mode vds_study_drive_mode_at(size_t k)
{
    return modes[k < VDS_STUDY_DRIVE_N_MODES ? k : 0];
}

/* Registry bit of a driveline by name (0 if it is not registered). */
static unsigned bit_of(const char *name)
{
    const int k = vds_driveline_index(name);
    return k >= 0 ? 1u << k : 0u;
}

vds_study_drive_config vds_study_drive_config_default(void)
{
    vds_study_drive_config c;
    memset(&c, 0, sizeof c);
    c.enabled = 1;
    c.distance_m = 300.0;
    c.speed_m_s = 3.5;
    c.power_W = 50000.0;
    c.circle_radius_m = 12.0;
    c.dt_s = 0.001;
    c.series_every_s = 0.05;
    c.seed = 1;
    c.own_terrain = 0;
    c.figure_mode = VDS_DRIVE_FIXED_OMEGA0;
    c.figure_drivelines = bit_of("locked") | bit_of("tcs") | bit_of("vds-oracle") | bit_of("vds");
    c.threads = 0;
    return c;
}

/* The ranges vds drive allows; VDS_OK or VDS_ERR_CONFIG with a message. */
static vds_status check_config(const vds_study_drive_config *c, char *err)
{
    const char *bad = NULL;
    if (!(c->distance_m > 0.0 && c->distance_m <= VDS_COURSE_MAX_M))
        bad = "distance: allowed 0 < distance <= 1e5 m";
    else if (!(c->speed_m_s > 0.0 && c->speed_m_s <= 30.0))
        bad = "speed: allowed 0 < V <= 30 m/s";
    else if (!(c->power_W > 0.0 && c->power_W <= 1e7))
        bad = "power: allowed 0 < P <= 1e7 W";
    else if (!(c->circle_radius_m >= 2.0 && c->circle_radius_m <= 1e6))
        bad = "circle radius: allowed 2 <= R <= 1e6 m";
    else if (!(c->dt_s >= 1e-5 && c->dt_s <= 0.01))
        bad = "dt: allowed 1e-5 <= dt <= 0.01 s";
    else if (!(c->series_every_s >= c->dt_s && c->series_every_s <= 10.0))
        bad = "series sampling: allowed dt <= every <= 10 s";
    else if (c->figure_mode != VDS_DRIVE_FIXED_OMEGA0 && c->figure_mode != VDS_DRIVE_SPEED &&
             c->figure_mode != VDS_DRIVE_POWER)
        bad = "figure mode: allowed fixed-omega0, speed, power";
    else if (c->threads < 0)
        bad = "threads: allowed 0 (the default) or more";
    if (!bad)
        return VDS_OK;
    snprintf(err, VDS_ERRMSG_LEN, "time-domain part: %s", bad);
    return VDS_ERR_CONFIG;
}

static const char *const dynamics_fields[VDS_STUDY_DRIVE_N_DYNAMICS] = {
    "h_cg_m", "yaw_inertia_kg_m2", "wheel_inertia_kg_m2", "sigma_x_m", "sigma_y_m",
    "motor_time_constant_s", "torque_bias_ratio"};

const char *vds_study_drive_dynamics_field(size_t k)
{
    return k < VDS_STUDY_DRIVE_N_DYNAMICS ? dynamics_fields[k] : NULL;
}

/* The dynamics fields vds_drive_prepare_vehicle filled: those that differ from the input (or
 * were not numbers there), in the order of dynamics_fields. */
static unsigned filled_fields(const vds_dynamics *in, const vds_dynamics *out)
{
    const double a[VDS_STUDY_DRIVE_N_DYNAMICS] = {
        in->h_cg_m, in->yaw_inertia_kg_m2, in->wheel_inertia_kg_m2, in->sigma_x_m,
        in->sigma_y_m, in->motor_time_constant_s, in->torque_bias_ratio};
    const double b[VDS_STUDY_DRIVE_N_DYNAMICS] = {
        out->h_cg_m, out->yaw_inertia_kg_m2, out->wheel_inertia_kg_m2, out->sigma_x_m,
        out->sigma_y_m, out->motor_time_constant_s, out->torque_bias_ratio};
    unsigned bits = 0;
    for (size_t k = 0; k < VDS_STUDY_DRIVE_N_DYNAMICS; ++k)
        if (!(a[k] == b[k]))
            bits |= 1u << k;
    return bits;
}

static int has_motor_limits(const vds_vehicle_spec *v)
{
    for (size_t i = 0; i < v->model.n && i < VDS_MAX_WHEELS; ++i)
        if (isfinite(v->info[i].T_max_N_m) || isfinite(v->info[i].omega_max_rad_s) ||
            isfinite(v->info[i].P_max_W))
            return 1;
    return 0;
}

/* The places and each (place, mode)'s configuration; the terrains into ter[]. */
static void make_places(vds_study_drive *d, const vds_terrain_spec *nsl,
                        const vds_terrain_spec *own, const vds_terrain_spec **ter)
{
    const vds_study_drive_config *c = &d->config;
    const size_t n_ter = c->own_terrain ? 2 : 1;
    d->n_places = 2 * n_ter;
    for (size_t p = 0; p < d->n_places; ++p) {
        vds_study_drive_place *pl = &d->place[p];
        const int is_own = p >= 2, circle = p % 2 == 1;
        ter[p] = is_own ? own : nsl;
        pl->own_terrain = is_own;
        snprintf(pl->key, sizeof pl->key, "%s-%s", is_own ? "terrain" : "nsl",
                 circle ? "circle" : "straight");
        snprintf(pl->terrain, sizeof pl->terrain, "%s", ter[p]->name);
        if (circle)
            snprintf(pl->course, sizeof pl->course, "circle:%.10g", c->circle_radius_m);
        else
            snprintf(pl->course, sizeof pl->course, "straight");
        pl->radius_m = circle ? c->circle_radius_m : 0.0;
        for (size_t m = 0; m < VDS_STUDY_DRIVE_N_MODES; ++m) {
            vds_study_drive_mode *md = &pl->mode[m];
            vds_drive_config *k = &md->config;
            *k = vds_drive_config_default();
            k->mode = modes[m];
            k->speed_m_s = modes[m] == VDS_DRIVE_SPEED ? c->speed_m_s : NAN;
            k->power_W = modes[m] == VDS_DRIVE_POWER ? c->power_W : NAN;
            k->distance_m = c->distance_m;
            k->dt_s = c->dt_s;
            k->seed = c->seed;
            k->steady = 0;
            k->series_every_s = c->series_every_s;
            k->keep_series = modes[m] == c->figure_mode && c->figure_drivelines != 0;
            vds_drive_mode_describe(k, &d->vehicle, md->holds_equal, sizeof md->holds_equal);
        }
    }
}

/* Every (place, mode, driveline) of the registry as a task; VDS_ERR_NOMEM if one ran out of
 * memory (its message in err), else VDS_OK: the runs' own statuses are in their metrics. */
static vds_status run_all(vds_study_drive *d, const vds_terrain_spec *const *ter,
                          const vds_course *course, char *err)
{
    const size_t per_place = VDS_STUDY_DRIVE_N_MODES * d->n_drivelines;
    const long n_tasks = (long)(d->n_places * per_place);
    const int nt = d->config.threads > 0 ? d->config.threads : omp_get_max_threads();
#pragma omp parallel for schedule(dynamic, 1) num_threads(nt)
    for (long t = 0; t < n_tasks; ++t) {
        const size_t p = (size_t)t / per_place, m = (size_t)t % per_place / d->n_drivelines;
        const size_t k = (size_t)t % d->n_drivelines;
        vds_study_drive_mode *md = &d->place[p].mode[m];
        const int keep = md->config.keep_series && ((d->config.figure_drivelines >> k) & 1u);
        const vds_status st = vds_drive_run_one(&d->vehicle, ter[p], &course[p], &md->config, k,
                                                md->config.seed, &md->metrics[k],
                                                keep ? &md->series[k] : NULL, md->message[k]);
        if (st == VDS_OK)
            md->message[k][0] = '\0';
    }
    for (size_t p = 0; p < d->n_places; ++p)
        for (size_t m = 0; m < VDS_STUDY_DRIVE_N_MODES; ++m)
            for (size_t k = 0; k < d->n_drivelines; ++k)
                if (d->place[p].mode[m].metrics[k].status == VDS_ERR_NOMEM) {
                    snprintf(err, VDS_ERRMSG_LEN, "time-domain part: %.480s",
                             d->place[p].mode[m].message[k]);
                    return VDS_ERR_NOMEM;
                }
    return VDS_OK;
}

/* The vehicle as vds drive takes it; 0 (with out->why) if it cannot. */
static int prepare(const vds_vehicle_spec *veh, vds_study_drive *d)
{
    char msg[VDS_ERRMSG_LEN];
    if (vds_drive_prepare_vehicle(veh, 1, &d->vehicle, msg) != VDS_OK) {
        snprintf(d->why, sizeof d->why, "%s", msg);
        return 0;
    }
    vds_drive_config probe = vds_drive_config_default();
    probe.dt_s = d->config.dt_s;
    if (vds_drive_check_sensors(&d->vehicle, &probe, msg) != VDS_OK) {
        snprintf(d->why, sizeof d->why, "vehicle %.63s: %.400s", veh->name, msg);
        return 0;
    }
    d->filled = filled_fields(&veh->dynamics, &d->vehicle.dynamics);
    d->motor_limited = has_motor_limits(&d->vehicle);
    d->V_a_star_m_s = d->vehicle.model.omega0_rad_s * vds_rolling_radius_base(&d->vehicle.model);
    return 1;
}

vds_status vds_study_drive_run(const vds_vehicle_spec *veh, const vds_terrain_spec *own,
                               const vds_study_drive_config *cfg, vds_study_drive *out,
                               char *err)
{
    char spare[VDS_ERRMSG_LEN];
    if (!err)
        err = spare;
    err[0] = '\0';
    if (!out)
        return VDS_ERR_INVALID;
    memset(out, 0, sizeof *out);
    if (!veh || !cfg || (cfg->enabled && cfg->own_terrain && !own)) {
        snprintf(err, VDS_ERRMSG_LEN, "time-domain part: a vehicle, a configuration and (with "
                                      "own_terrain) a terrain are needed");
        return VDS_ERR_INVALID;
    }
    out->config = *cfg;
    vds_drivelines(&out->n_drivelines);
    if (!cfg->enabled)
        return VDS_OK;
    vds_status st = check_config(cfg, err);
    if (st != VDS_OK || !prepare(veh, out))
        return st;
    vds_terrain_spec nsl;
    if (vds_terrain_preset("nsl", &nsl) != 0) {
        snprintf(err, VDS_ERRMSG_LEN, "time-domain part: the nsl terrain preset is missing");
        return VDS_ERR_CONFIG;
    }
    out->place = calloc(VDS_STUDY_DRIVE_MAX_PLACES, sizeof out->place[0]);
    if (!out->place) {
        snprintf(err, VDS_ERRMSG_LEN, "time-domain part: out of memory");
        return VDS_ERR_NOMEM;
    }
    const vds_terrain_spec *ter[VDS_STUDY_DRIVE_MAX_PLACES];
    make_places(out, &nsl, own, ter);
    vds_course course[VDS_STUDY_DRIVE_MAX_PLACES];
    memset(course, 0, sizeof course);
    const vds_steering steer = vds_steering_default(); /* the courses' margin as vds drive's */
    for (size_t p = 0; p < out->n_places && st == VDS_OK; ++p)
        st = vds_course_make(out->place[p].course, cfg->distance_m,
                             100.0 + 40.0 * steer.lookahead_time_s, &course[p], err);
    if (st == VDS_OK)
        st = run_all(out, ter, course, err);
    for (size_t p = 0; p < out->n_places; ++p)
        vds_course_free(&course[p]);
    if (st != VDS_OK) {
        vds_study_drive_free(out);
        return st;
    }
    out->available = 1;
    return VDS_OK;
}

void vds_study_drive_free(vds_study_drive *d)
{
    if (!d)
        return;
    for (size_t p = 0; d->place && p < d->n_places; ++p)
        for (size_t m = 0; m < VDS_STUDY_DRIVE_N_MODES; ++m)
            for (size_t k = 0; k < VDS_DRIVE_MAX_DRIVELINES; ++k)
                vds_drive_series_free(&d->place[p].mode[m].series[k]);
    free(d->place);
    d->place = NULL;
    d->n_places = 0;
    d->available = 0;
}
