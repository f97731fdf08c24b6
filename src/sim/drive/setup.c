/* The vehicle, terrain, course and configuration checks of vds drive (drive.h, sim_impl.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "sim_impl.h"
#include "vds/model.h"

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

static int within(double x, double lo, double hi) { return x >= lo && x <= hi; }

/* The model's part of the vehicle (vds_vehicle_check's domain, model.h), the field named. */
static vds_status check_model(const vds_vehicle_spec *v, char *err)
{
    const vds_vehicle *m = &v->model;
    if (m->n < 2 || m->n > VDS_MAX_WHEELS) {
        snprintf(err, VDS_ERRMSG_LEN, "vehicle %.63s: %zu wheels; allowed: 2 to %d", v->name, m->n,
                 VDS_MAX_WHEELS);
        return VDS_ERR_WHEEL_COUNT;
    }
    const struct {
        const char *name;
        double value, lo, hi;
    } f[] = {{"u_fd", m->u_fd, VDS_U_FD_MIN, VDS_U_FD_MAX},
             {"omega0_rad_s (from V_a_star_m_s)", m->omega0_rad_s, VDS_OMEGA0_MIN, VDS_OMEGA0_MAX},
             {"F_sum_N", m->F_sum_N, 0.0, VDS_F_SUM_MAX_N}};
    for (size_t k = 0; k < sizeof f / sizeof f[0]; ++k)
        if (!within(f[k].value, f[k].lo, f[k].hi)) {
            snprintf(err, VDS_ERRMSG_LEN, "vehicle %.63s: field '%s': value %.6g; allowed: %g to %g%s",
                     v->name, f[k].name, f[k].value, f[k].lo, f[k].hi,
                     k == 2 ? " (vds drive applies F_sum as a resistance to motion)" : "");
            return VDS_ERR_CONFIG;
        }
    if (!(v->mass_kg > 0.0 && isfinite(v->mass_kg) && v->g_m_s2 > 0.0 && isfinite(v->g_m_s2))) {
        snprintf(err, VDS_ERRMSG_LEN, "vehicle %.63s: field '%s': value %.6g; allowed: finite, > 0",
                 v->name, v->mass_kg > 0.0 && isfinite(v->mass_kg) ? "g_m_s2" : "mass_kg",
                 v->mass_kg > 0.0 && isfinite(v->mass_kg) ? v->g_m_s2 : v->mass_kg);
        return VDS_ERR_CONFIG;
    }
    for (size_t i = 0; i < m->n; ++i) {
        const vds_wheel *w = &m->wheel[i];
        const struct {
            const char *name;
            double value, lo, hi;
        } g[] = {{"r0_m", w->r0_m, VDS_R0_MIN_M, VDS_R0_MAX_M},
                 {"K_x_N", w->K_x_N, VDS_K_X_MIN_N, VDS_K_X_MAX_N},
                 {"mu_px", w->traction.mu_px, VDS_MU_MIN, VDS_MU_MAX},
                 {"R_z_N", w->traction.R_z_N, VDS_R_Z_MIN_N, VDS_R_Z_MAX_N},
                 {"k", w->traction.k, VDS_K_MIN, VDS_K_MAX}};
        for (size_t k = 0; k < sizeof g / sizeof g[0]; ++k)
            if (!within(g[k].value, g[k].lo, g[k].hi)) {
                snprintf(err, VDS_ERRMSG_LEN, "vehicle %.63s: field 'wheels[%zu].%s': value %.6g; "
                         "allowed: %g to %g", v->name, i, g[k].name, g[k].value, g[k].lo, g[k].hi);
                return VDS_ERR_CONFIG;
            }
        const vds_wheel_info *in = &v->info[i];
        if (in->axle < 1 || in->axle > VDS_MAX_AXLES || !vds_side_name(in->side)) {
            snprintf(err, VDS_ERRMSG_LEN, "vehicle %.63s: field 'wheels[%zu]': axle %d, side %d; "
                     "allowed: axles 1 to %d, sides left, right, center", v->name, i, in->axle,
                     (int)in->side, VDS_MAX_AXLES);
            return VDS_ERR_CONFIG;
        }
    }
    const struct {
        const char *name;
        double value;
    } d[] = {{"geometry.tread_m", v->geometry.tread_m},
             {"geometry.wheelbase_m", v->geometry.wheelbase_m},
             {"geometry.cornering_stiffness_N_rad", v->geometry.cornering_stiffness_N_rad},
             {"dynamics.h_cg_m", v->dynamics.h_cg_m},
             {"dynamics.yaw_inertia_kg_m2", v->dynamics.yaw_inertia_kg_m2},
             {"dynamics.wheel_inertia_kg_m2", v->dynamics.wheel_inertia_kg_m2},
             {"dynamics.sigma_x_m", v->dynamics.sigma_x_m},
             {"dynamics.sigma_y_m", v->dynamics.sigma_y_m},
             {"dynamics.motor_time_constant_s", v->dynamics.motor_time_constant_s},
             {"dynamics.torque_bias_ratio", v->dynamics.torque_bias_ratio}};
    for (size_t k = 0; k < sizeof d / sizeof d[0]; ++k)
        if (!(d[k].value >= 0.0 && isfinite(d[k].value)) ||
            (k + 1 == sizeof d / sizeof d[0] && d[k].value != 0.0 && d[k].value < 1.0)) {
            snprintf(err, VDS_ERRMSG_LEN, "vehicle %.63s: field '%s': value %.6g; allowed: finite, "
                     "%s", v->name, d[k].name, d[k].value,
                     k + 1 == sizeof d / sizeof d[0] ? "0 (not given) or >= 1" : ">= 0 (0: not given)");
            return VDS_ERR_CONFIG;
        }
    if (vds_vehicle_spec_check(v) != VDS_OK) {
        snprintf(err, VDS_ERRMSG_LEN, "vehicle %.63s: not valid (vds_vehicle_spec_check: the traction "
                 "law, axle positions, motor limits, geometry, dynamics or sensors are outside their "
                 "ranges, docs/vehicle-file.md)", v->name);
        return VDS_ERR_CONFIG;
    }
    return VDS_OK;
}

/* What vds drive needs beyond the model: geometry, two axles (vds_drive_prepare_vehicle). */
static vds_status check_geometry(const vds_vehicle_spec *in, char *err)
{
    char missing[300] = "";
    const vds_geometry *g = &in->geometry;
    if (!(g->tread_m > 0.0))
        add_name(missing, sizeof missing, "geometry.tread_m");
    if (!(g->wheelbase_m > 0.0))
        add_name(missing, sizeof missing, "geometry.wheelbase_m");
    if (!(g->cornering_stiffness_N_rad > 0.0))
        add_name(missing, sizeof missing, "geometry.cornering_stiffness_N_rad");
    if (missing[0]) {
        snprintf(err, VDS_ERRMSG_LEN, "vehicle %.63s: vds drive needs %s (docs/vehicle-file.md)",
                 in->name, missing);
        return VDS_ERR_CONFIG;
    }
    if (g->n_axles < 2) {
        snprintf(err, VDS_ERRMSG_LEN, "vehicle %.63s: vds drive needs wheels on two axles or more "
                                      "(it steers axle 1)", in->name);
        return VDS_ERR_CONFIG;
    }
    return VDS_OK;
}

vds_status drive_check_vehicle(const vds_vehicle_spec *v, char *err)
{
    vds_status st = check_model(v, err);
    if (st == VDS_OK)
        st = check_geometry(v, err);
    if (st != VDS_OK)
        return st;
    const vds_dynamics *d = &v->dynamics;
    const struct {
        const char *name;
        double value;
    } f[] = {{"h_cg_m", d->h_cg_m},
             {"yaw_inertia_kg_m2", d->yaw_inertia_kg_m2},
             {"wheel_inertia_kg_m2", d->wheel_inertia_kg_m2},
             {"sigma_x_m", d->sigma_x_m},
             {"sigma_y_m", d->sigma_y_m},
             {"motor_time_constant_s", d->motor_time_constant_s}};
    for (size_t k = 0; k < sizeof f / sizeof f[0]; ++k)
        if (!(f[k].value > 0.0)) {
            snprintf(err, VDS_ERRMSG_LEN, "vehicle %.63s: field 'dynamics.%s': value %.6g; allowed: "
                     "> 0 (vds_drive_prepare_vehicle fills or refuses a missing one)", v->name,
                     f[k].name, f[k].value);
            return VDS_ERR_CONFIG;
        }
    return VDS_OK;
}

vds_status vds_drive_prepare_vehicle(const vds_vehicle_spec *in, int reference_dynamics,
                                     vds_vehicle_spec *out, char *err)
{
    char spare[VDS_ERRMSG_LEN];
    if (!err)
        err = spare;
    if (!in || !out) {
        snprintf(err, VDS_ERRMSG_LEN, "vds_drive_prepare_vehicle: %s is NULL", in ? "out" : "in");
        return VDS_ERR_INVALID;
    }
    /* a dynamics field that is not a positive number (0, negative, NaN) is missing */
    vds_vehicle_spec v = *in;
    vds_dynamics *d = &v.dynamics;
    double *const given[] = {&d->h_cg_m, &d->yaw_inertia_kg_m2, &d->wheel_inertia_kg_m2,
                             &d->sigma_x_m, &d->sigma_y_m, &d->motor_time_constant_s};
    for (size_t k = 0; k < sizeof given / sizeof given[0]; ++k)
        if (!(*given[k] > 0.0))
            *given[k] = 0.0;
    vds_status st = check_model(&v, err);
    if (st == VDS_OK)
        st = check_geometry(&v, err);
    if (st != VDS_OK)
        return st;
    const vds_geometry *g = &in->geometry;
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
    char missing[300] = "";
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
    if (reference_dynamics && d->torque_bias_ratio == 0.0)
        d->torque_bias_ratio = 2.5;
    *out = v;
    return drive_check_vehicle(out, err);
}

/* One range rule of the configuration: the field's name, its value and what is allowed. */
typedef struct {
    const char *name;
    double value, lo, hi;
    int lo_open;
    const char *unit;
} config_rule;

static const char *config_field_error(const vds_drive_config *c, char *buf, size_t cap)
{
    const vds_drive_params *p = &c->params;
    const vds_steering *s = &c->steering;
    const config_rule r[] = {
        {"distance_m", c->distance_m, 0.0, VDS_COURSE_MAX_M, 1, "m"},
        {"dt_s", c->dt_s, VDS_DRIVE_DT_MIN_S, VDS_DRIVE_DT_MAX_S, 0, "s"},
        {"terrain_dx_m", c->terrain_dx_m, 1e-3, 1.0, 0, "m"},
        {"stuck_abort_s", c->stuck_abort_s, 2.0, 1e6, 1, "s (above the stuck criterion's 2 s)"},
        {"steady_max_s", c->steady_max_s, 1.0, 1e5, 1, "s"},
        {"time_limit_s", c->time_limit_s, 0.0, 1e7, 0, "s (0: max(120 s, 20 distance / V))"},
        {"series_every_s", c->series_every_s, c->dt_s, 10.0, 0, "s (from dt_s)"},
        {"params.speed_loop_rate_hz", p->speed_loop_rate_hz, 0.0, 1e6, 1, "Hz"},
        {"params.speed_loop_bandwidth_hz", p->speed_loop_bandwidth_hz, 0.0, 1e4, 1, "Hz"},
        {"params.slip_threshold", p->slip_threshold, 0.0, 10.0, 1, ""},
        {"params.tcs_response_s", p->tcs_response_s, 0.0, 10.0, 0, "s"},
        {"params.ev_slip_response_s", p->ev_slip_response_s, 0.0, 10.0, 0, "s"},
        {"params.brake_max_N_m", p->brake_max_N_m, 0.0, 1e8, 0, "N m"},
        {"params.vds_rate_hz", p->vds_rate_hz, 0.0, 1e6, 1, "Hz"},
        {"params.latency_s", p->latency_s, 0.0, VDS_DRIVE_LATENCY_MAX_S, 0, "s"},
        {"steering.lookahead_min_m", s->lookahead_min_m, 0.0, 1e3, 1, "m"},
        {"steering.lookahead_time_s", s->lookahead_time_s, 0.0, 100.0, 0, "s"},
        {"steering.delta_max_rad", s->delta_max_rad, 0.0, 1.5, 1, "rad (below 1.5)"},
    };
    for (size_t k = 0; k < sizeof r / sizeof r[0]; ++k) {
        const int lo_ok = r[k].lo_open ? r[k].value > r[k].lo : r[k].value >= r[k].lo;
        if (lo_ok && r[k].value <= r[k].hi)
            continue;
        snprintf(buf, cap, "%s: value %.6g; allowed: %g %s %s <= %g %s", r[k].name, r[k].value,
                 r[k].lo, r[k].lo_open ? "<" : "<=", r[k].name, r[k].hi, r[k].unit);
        return buf;
    }
    return NULL;
}

vds_status vds_drive_check_config(const vds_drive_config *c, char *err)
{
    char spare[VDS_ERRMSG_LEN];
    if (!err)
        err = spare;
    if (!c) {
        snprintf(err, VDS_ERRMSG_LEN, "vds_drive_check_config: the configuration is NULL");
        return VDS_ERR_INVALID;
    }
    size_t n;
    vds_drivelines(&n);
    char buf[300];
    const char *bad = NULL;
    if (c->mode != VDS_DRIVE_FIXED_OMEGA0 && c->mode != VDS_DRIVE_SPEED && c->mode != VDS_DRIVE_POWER) {
        snprintf(buf, sizeof buf, "mode: value %d; allowed: %d (fixed-omega0), %d (speed), %d (power)",
                 (int)c->mode, VDS_DRIVE_FIXED_OMEGA0, VDS_DRIVE_SPEED, VDS_DRIVE_POWER);
        bad = buf;
    } else if (c->drivelines == 0 || (c->drivelines >> n) != 0) {
        snprintf(buf, sizeof buf, "drivelines: mask 0x%x; allowed: bits 0 to %zu (the registry), at "
                 "least one", c->drivelines, n - 1);
        bad = buf;
    } else if (c->mode == VDS_DRIVE_SPEED && !(c->speed_m_s >= 0.2 && c->speed_m_s <= 30.0)) {
        /* below twice the stuck criterion (0.1 m/s) every run would end "stuck" */
        snprintf(buf, sizeof buf, "speed mode: the target speed_m_s %.6g; allowed: 0.2 <= V <= 30 m/s",
                 c->speed_m_s);
        bad = buf;
    } else if (c->mode == VDS_DRIVE_POWER && !(c->power_W >= 1.0 && c->power_W <= 1e7)) {
        snprintf(buf, sizeof buf, "power mode: the budget power_W %.6g; allowed: 1 <= P <= 1e7 W",
                 c->power_W);
        bad = buf;
    } else if (c->params.vds_norm_auto != 0 && c->params.vds_norm_auto != 1) {
        snprintf(buf, sizeof buf, "params.vds_norm_auto: value %d; allowed: 0, 1", c->params.vds_norm_auto);
        bad = buf;
    } else if (!c->params.vds_norm_auto && !vds_normalization_name(c->params.vds_norm)) {
        snprintf(buf, sizeof buf, "params.vds_norm: value %d; allowed: a vds_normalization",
                 (int)c->params.vds_norm);
        bad = buf;
    } else if (c->series_max_values > VDS_DRIVE_SERIES_MAX_VALUES) {
        snprintf(buf, sizeof buf, "series_max_values: value %zu; allowed: 0 (the cap, %zu) to %zu",
                 c->series_max_values, (size_t)VDS_DRIVE_SERIES_MAX_VALUES,
                 (size_t)VDS_DRIVE_SERIES_MAX_VALUES);
        bad = buf;
    } else {
        bad = config_field_error(c, buf, sizeof buf);
    }
    if (bad) {
        snprintf(err, VDS_ERRMSG_LEN, "invalid drive configuration: %s", bad);
        return VDS_ERR_CONFIG;
    }
    return VDS_OK;
}

vds_status drive_check_course(const vds_course *c, double distance_m, char *err)
{
    if (!c) {
        snprintf(err, VDS_ERRMSG_LEN, "the course is NULL");
        return VDS_ERR_INVALID;
    }
    const int kind_ok = c->kind == VDS_COURSE_STRAIGHT || c->kind == VDS_COURSE_CIRCLE ||
                        c->kind == VDS_COURSE_FILE;
    if (!kind_ok || !c->x_m || !c->y_m || !c->psi_rad || !c->kappa_1_m || c->n < 2 ||
        c->n > (size_t)(3.0 * VDS_COURSE_MAX_M / VDS_COURSE_DS_M) || !(c->ds_m > 0.0) ||
        !isfinite(c->ds_m) || !isfinite(c->s0_m) || !(c->kappa_max_1_m >= 0.0) ||
        !isfinite(c->kappa_max_1_m)) {
        snprintf(err, VDS_ERRMSG_LEN, "course '%.63s': not a course table (make it with "
                 "vds_course_make or vds_course_parse)", c->name[sizeof c->name - 1] ? "?" : c->name);
        return VDS_ERR_INVALID;
    }
    const double end = c->s0_m + (double)(c->n - 1) * c->ds_m;
    if (!(end >= distance_m)) {
        snprintf(err, VDS_ERRMSG_LEN, "course '%.63s': its table ends at %.6g m, before the distance "
                 "%.6g m; allowed: a course made for the distance or longer", c->name, end,
                 distance_m);
        return VDS_ERR_CONFIG;
    }
    return VDS_OK;
}

vds_status drive_check_inputs(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                              const vds_course *course, const vds_drive_config *cfg, char *err)
{
    if (!veh || !ter || !course || !cfg) {
        snprintf(err, VDS_ERRMSG_LEN, "vds drive: the %s is NULL",
                 !veh ? "vehicle" : !ter ? "terrain" : !course ? "course" : "configuration");
        return VDS_ERR_INVALID;
    }
    vds_status st = vds_drive_check_config(cfg, err);
    if (st == VDS_OK)
        st = drive_check_vehicle(veh, err);
    if (st == VDS_OK)
        st = vds_track_check_spec(ter, veh, err);
    if (st == VDS_OK)
        st = drive_check_course(course, cfg->distance_m, err);
    if (st == VDS_OK && cfg->mode == VDS_DRIVE_SPEED && !(veh->model.F_sum_N > 0.0)) {
        /* the VDS drivelines hold the driver's power as their budget; with no resistance the
         * quasi-static optimum needs no power at any speed and sits at the speed bounds (power
         * mode is refused the same way by the operating point: nothing to scale) */
        snprintf(err, VDS_ERRMSG_LEN, "vehicle %.63s: resistance F_sum_N %.6g N; the speed mode "
                 "needs F_sum_N > 0 (the VDS's power budget binds only against a resistance); use "
                 "fixed-omega0", veh->name, veh->model.F_sum_N);
        st = VDS_ERR_CONFIG;
    }
    return st;
}

void vds_drive_mode_describe(const vds_drive_config *c, const vds_vehicle_spec *veh, char *buf,
                             size_t cap)
{
    if (!buf || cap == 0)
        return;
    if (!c || !veh) {
        buf[0] = '\0';
        return;
    }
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
