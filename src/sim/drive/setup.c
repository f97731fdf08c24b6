/* The vehicle and configuration checks of vds drive (drive.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "vds/drive.h"

vds_drive_config vds_drive_config_default(void)
{
    vds_drive_config c;
    memset(&c, 0, sizeof c);
    c.mode = VDS_DRIVE_FIXED_OMEGA0;
    c.speed_m_s = NAN;
    c.power_W = NAN;
    c.distance_m = 1000.0;
    c.dt_s = 0.001;
    c.terrain_dx_m = 0.02;
    c.seed = 1;
    size_t n;
    vds_drivelines(&n);
    c.drivelines = (1u << n) - 1u;
    c.params = vds_drive_params_default();
    c.steering = vds_steering_default();
    c.steady = 1;
    c.steady_max_s = 200.0;
    c.stuck_abort_s = 20.0;
    c.time_limit_s = 0.0;
    c.series_every_s = 0.01;
    c.keep_series = 0;
    c.progress = NULL;
    c.progress_ctx = NULL;
    return c;
}

/* Appends a name to a comma-separated list. */
static void add_name(char *list, size_t cap, const char *name)
{
    if (list[0])
        strncat(list, ", ", cap - strlen(list) - 1);
    strncat(list, name, cap - strlen(list) - 1);
}

vds_status vds_drive_prepare_vehicle(const vds_vehicle_spec *in, int reference_dynamics,
                                     vds_vehicle_spec *out, char *err)
{
    *out = *in;
    char missing[300] = "";
    const vds_geometry *g = &in->geometry;
    if (!(g->tread_m > 0.0))
        add_name(missing, sizeof missing, "geometry.tread_m");
    if (!(g->wheelbase_m > 0.0))
        add_name(missing, sizeof missing, "geometry.wheelbase_m");
    if (!(g->cornering_stiffness_N_rad > 0.0))
        add_name(missing, sizeof missing, "geometry.cornering_stiffness_N_rad");
    if (missing[0]) {
        snprintf(err, VDS_ERRMSG_LEN, "vehicle %s: vds drive needs %s (docs/vehicle-file.md)",
                 in->name, missing);
        return VDS_ERR_CONFIG;
    }
    if (g->n_axles < 2) {
        snprintf(err, VDS_ERRMSG_LEN, "vehicle %s: vds drive needs wheels on two axles or more "
                                      "(it steers axle 1)", in->name);
        return VDS_ERR_CONFIG;
    }
    if (!(in->model.F_sum_N >= 0.0)) {
        snprintf(err, VDS_ERRMSG_LEN, "vehicle %s: F_sum_N %g: vds drive applies F_sum as a "
                                      "resistance to motion; allowed: F_sum >= 0", in->name,
                 in->model.F_sum_N);
        return VDS_ERR_CONFIG;
    }
    vds_dynamics *d = &out->dynamics;
    struct {
        double *v;
        const char *name;
        double reference;
    } f[] = {
        {&d->h_cg_m, "dynamics.h_cg_m", 1.1},
        {&d->yaw_inertia_kg_m2, "dynamics.yaw_inertia_kg_m2",
         in->mass_kg * (g->wheelbase_m * g->wheelbase_m + g->tread_m * g->tread_m) / 12.0},
        {&d->wheel_inertia_kg_m2, "dynamics.wheel_inertia_kg_m2", 12.0},
        {&d->sigma_x_m, "dynamics.sigma_x_m", 0.4},
        {&d->sigma_y_m, "dynamics.sigma_y_m", 0.6},
        {&d->motor_time_constant_s, "dynamics.motor_time_constant_s", 0.005},
    };
    for (size_t k = 0; k < sizeof f / sizeof f[0]; ++k) {
        if (*f[k].v > 0.0)
            continue;
        if (reference_dynamics)
            *f[k].v = f[k].reference;
        else
            add_name(missing, sizeof missing, f[k].name);
    }
    if (missing[0]) {
        snprintf(err, VDS_ERRMSG_LEN,
                 "vehicle %.63s: vds drive needs %.250s (give them in the vehicle file's dynamics "
                 "section, or use --reference-dynamics for the reference values of "
                 "docs/dynamics.md)", in->name, missing);
        return VDS_ERR_CONFIG;
    }
    if (reference_dynamics && !(d->torque_bias_ratio >= 1.0))
        d->torque_bias_ratio = 2.5;
    return VDS_OK;
}

vds_status vds_drive_check_config(const vds_drive_config *c, char *err)
{
    size_t n;
    vds_drivelines(&n);
    const char *bad = NULL;
    if (!(c->distance_m > 0.0 && c->distance_m <= VDS_COURSE_MAX_M))
        bad = "distance: allowed 0 < distance <= 1e5 m";
    else if (!(c->dt_s >= 1e-5 && c->dt_s <= 0.01))
        bad = "dt: allowed 1e-5 <= dt <= 0.01 s";
    else if (!(c->terrain_dx_m > 0.0 && c->terrain_dx_m <= 1.0))
        bad = "terrain grid step: allowed 0 < dx <= 1 m";
    else if (c->drivelines == 0 || (c->drivelines >> n) != 0)
        bad = "drivelines: choose at least one of the registered drivelines";
    else if (c->mode == VDS_DRIVE_SPEED && !(c->speed_m_s > 0.0 && c->speed_m_s <= 30.0))
        bad = "speed mode: the target speed must be 0 < V <= 30 m/s";
    else if (c->mode == VDS_DRIVE_POWER && !(c->power_W > 0.0 && c->power_W <= 1e7))
        bad = "power mode: the budget must be 0 < P <= 1e7 W";
    else if (!(c->stuck_abort_s > 2.0) || !(c->steady_max_s > 1.0) || !(c->time_limit_s >= 0.0))
        bad = "stuck_abort_s must exceed 2 s (the stuck criterion), steady_max_s 1 s";
    else if (!(c->series_every_s > 0.0))
        bad = "series sampling interval must be > 0";
    else if (!(c->params.speed_loop_rate_hz > 0.0 && c->params.speed_loop_bandwidth_hz > 0.0 &&
               c->params.vds_rate_hz > 0.0 && c->params.slip_threshold > 0.0 &&
               c->params.tcs_response_s >= 0.0 && c->params.ev_slip_response_s >= 0.0 &&
               c->params.brake_max_N_m >= 0.0))
        bad = "controller settings must be positive";
    else if (!(c->params.latency_s >= 0.0 && c->params.latency_s <= VDS_DRIVE_LATENCY_MAX_S))
        bad = "latency: allowed 0 <= latency <= 0.5 s";
    else if (!(c->steering.lookahead_min_m > 0.0 && c->steering.lookahead_time_s >= 0.0 &&
               c->steering.delta_max_rad > 0.0 && c->steering.delta_max_rad < 1.5))
        bad = "steering settings out of range";
    if (bad) {
        snprintf(err, VDS_ERRMSG_LEN, "invalid drive configuration: %s", bad);
        return VDS_ERR_CONFIG;
    }
    return VDS_OK;
}

void vds_drive_mode_describe(const vds_drive_config *c, const vds_vehicle_spec *veh, char *buf,
                             size_t cap)
{
    switch (c->mode) {
    case VDS_DRIVE_FIXED_OMEGA0:
        snprintf(buf, cap, "fixed-omega0: transfer-case speed omega_0 = %.4g rad/s held for every "
                 "driveline (mean wheel speed omega_0/u_fd; the VDS's ratio sum n u_fd), resistance "
                 "F_sum = %.6g N (the paper's setting); compare speed", veh->model.omega0_rad_s,
                 veh->model.F_sum_N);
        return;
    case VDS_DRIVE_SPEED:
        snprintf(buf, cap, "speed: a driver holds the vehicle speed at %.4g m/s for every driveline "
                 "(the VDS optimizes for the power it asks), resistance F_sum = %.6g N; compare "
                 "energy per km, slip loss, stuck events",
                 c->speed_m_s, veh->model.F_sum_N);
        return;
    case VDS_DRIVE_POWER:
        snprintf(buf, cap, "power: a driver holds the motors' total power at %.6g W for every "
                 "driveline (the VDS optimizes for that power), resistance F_sum = %.6g N; compare "
                 "speed", c->power_W,
                 veh->model.F_sum_N);
        return;
    }
    snprintf(buf, cap, "unknown mode");
}
