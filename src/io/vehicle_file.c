#include "vds/vehicle_file.h"

#include <cjson/cJSON.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "input_file.h"
#include "json_read.h"

/*
 * Allowed ranges, as "lo, lo_open, hi, hi_open" for jr_number (docs/vehicle-file.md, "Ranges",
 * argues each one). Inside them the model and the optimizer stay far from overflow and underflow.
 */
#define R_MASS 1.0, 0, 1e7, 0           /* mass_kg */
#define R_G 0.1, 0, 100.0, 0            /* g_m_s2 */
#define R_U_FD 0.01, 0, 1000.0, 0       /* u_fd */
#define R_V_A_STAR 1e-3, 0, 1000.0, 0   /* V_a_star_m_s */
#define R_OMEGA0 1e-3, 0, 1e5, 0        /* omega_0_rad_s */
#define R_FORCE -1e9, 0, 1e9, 0         /* F_sum_N, drawbar_pull_N */
#define R_F_R 0.0, 0, 1.0, 0            /* rolling_resistance_coefficient */
#define R_ACCEL -100.0, 0, 100.0, 0     /* acceleration_m_s2 */
#define R_DRAG 0.0, 0, 1e9, 0           /* air_drag_N */
#define R_GRADE -90.0, 1, 90.0, 1       /* grade_deg */
#define R_AXLE 1.0, 0, (double)VDS_MAX_AXLES, 0
#define R_R_Z 1.0, 0, 1e8, 0            /* R_z_N */
#define R_R0 0.01, 0, 10.0, 0           /* r0_m */
#define R_K_X 1.0, 0, 1e10, 0           /* K_x_N */
#define R_MU 0.001, 0, 5.0, 0           /* mu_px */
#define R_K 0.01, 0, 1000.0, 0          /* k */
#define R_T_MAX 0.01, 0, 1e7, 0         /* motor.T_max_N_m */
#define R_OMEGA_MAX 1e-3, 0, 1e5, 0     /* motor.omega_max_rad_s */
#define R_P_MAX 1.0, 0, 1e9, 0          /* motor.P_max_W */
#define R_TREAD 0.1, 0, 20.0, 0         /* geometry.tread_m */
#define R_WHEELBASE 0.1, 0, 50.0, 0     /* geometry.wheelbase_m, the last axle_x_m */
#define R_C_ALPHA 1.0, 0, 1e8, 0        /* geometry.cornering_stiffness_N_rad */
#define AXLE_X_MAX_M 50.0               /* geometry.axle_x_m[a] */
#define AXLE_X_MIN_LAST_M 0.1           /* the last axle_x_m: the wheelbase */
#define R_H_CG 0.01, 0, 20.0, 0         /* dynamics.h_cg_m */
#define R_I_Z 1e-3, 0, 1e9, 0           /* dynamics.yaw_inertia_kg_m2 */
#define R_J 1e-4, 0, 1e5, 0             /* dynamics.wheel_inertia_kg_m2 */
#define R_SIGMA 1e-3, 0, 100.0, 0       /* dynamics.sigma_x_m, sigma_y_m */
#define R_TAU 1e-5, 0, 10.0, 0          /* dynamics.motor_time_constant_s */
#define R_TBR 1.0, 0, 100.0, 0          /* dynamics.torque_bias_ratio */

static int read_motor(jr_ctx *c, const cJSON *m, const char *path, vds_wheel_info *info)
{
    static const char *const keys[] = {"T_max_N_m", "omega_max_rad_s", "P_max_W", NULL};
    if (!cJSON_IsObject(m)) {
        jr_fail(c, path, "must be an object with keys T_max_N_m, omega_max_rad_s, P_max_W");
        return 0;
    }
    return jr_known_keys(c, m, path, keys) &&
           jr_number(c, m, path, "T_max_N_m", 0, HUGE_VAL, R_T_MAX, &info->T_max_N_m) &&
           jr_number(c, m, path, "omega_max_rad_s", 0, HUGE_VAL, R_OMEGA_MAX,
                     &info->omega_max_rad_s) &&
           jr_number(c, m, path, "P_max_W", 0, HUGE_VAL, R_P_MAX, &info->P_max_W);
}

static int read_wheel(jr_ctx *c, const cJSON *w, const char *path, vds_wheel *wheel,
                      vds_wheel_info *info)
{
    static const char *const keys[] = {"name",  "axle", "side", "R_z_N", "r0_m",  "K_x_N",
                                       "mu_px", "k",    "traction_law", "motor", NULL};
    if (!cJSON_IsObject(w)) {
        jr_fail(c, path, "must be an object describing one wheel");
        return 0;
    }
    double axle;
    char law[32], side[16], p[256], safe[64];
    if (!jr_known_keys(c, w, path, keys) ||
        !jr_name(c, w, path, "name", 1, NULL, JR_WHEEL_NAME, info->name, sizeof info->name) ||
        !jr_number(c, w, path, "axle", 1, 0, R_AXLE, &axle) ||
        !jr_string(c, w, path, "side", 1, NULL, side, sizeof side) ||
        !jr_number(c, w, path, "R_z_N", 1, 0, R_R_Z, &wheel->traction.R_z_N) ||
        !jr_number(c, w, path, "r0_m", 1, 0, R_R0, &wheel->r0_m) ||
        !jr_number(c, w, path, "K_x_N", 1, 0, R_K_X, &wheel->K_x_N) ||
        !jr_number(c, w, path, "mu_px", 1, 0, R_MU, &wheel->traction.mu_px) ||
        !jr_number(c, w, path, "k", 1, 0, R_K, &wheel->traction.k) ||
        !jr_string(c, w, path, "traction_law", 0, "exponential", law, sizeof law))
        return 0;
    if (axle != floor(axle)) {
        char xs[32];
        jr_shortest(xs, sizeof xs, axle);
        jr_path(p, sizeof p, path, "axle");
        jr_fail(c, p, "value %s is not a whole number; allowed: 1 to %d", xs, VDS_MAX_AXLES);
        return 0;
    }
    info->axle = (int)axle;
    if (vds_side_parse(side, &info->side) != VDS_OK) {
        jr_escape(safe, sizeof safe, side, strlen(side), 40);
        jr_path(p, sizeof p, path, "side");
        jr_fail(c, p, "value \"%s\"; allowed: \"left\", \"right\", \"center\"", safe);
        return 0;
    }
    if (strcmp(law, "exponential") == 0) {
        wheel->traction.law = VDS_TRACTION_EXPONENTIAL;
    } else {
        jr_escape(safe, sizeof safe, law, strlen(law), 40);
        jr_path(p, sizeof p, path, "traction_law");
        jr_fail(c, p, "value \"%s\"; allowed: \"exponential\"", safe);
        return 0;
    }
    const cJSON *m = cJSON_GetObjectItemCaseSensitive(w, "motor");
    if (m) {
        jr_path(p, sizeof p, path, "motor");
        return read_motor(c, m, p, info);
    }
    return 1;
}

static int read_resistance(jr_ctx *c, const cJSON *r, vds_vehicle_spec *spec)
{
    static const char *const keys[] = {"F_sum_N", "rolling_resistance_coefficient",
                                       "drawbar_pull_N", "acceleration_m_s2", "air_drag_N",
                                       "grade_deg", NULL};
    if (!cJSON_IsObject(r)) {
        jr_fail(c, "resistance", "must be an object: {\"F_sum_N\": ...} or the parts of Eq. (2)");
        return 0;
    }
    if (!jr_known_keys(c, r, "resistance", keys))
        return 0;
    const int has_total = cJSON_GetObjectItemCaseSensitive(r, "F_sum_N") != NULL;
    int parts = 0;
    for (int i = 1; keys[i]; ++i)
        parts += cJSON_GetObjectItemCaseSensitive(r, keys[i]) != NULL;
    if (has_total && parts) {
        jr_fail(c, "resistance", "gives both F_sum_N and parts of Eq. (2); allowed: one of the two");
        return 0;
    }
    if (has_total)
        return jr_number(c, r, "resistance", "F_sum_N", 1, 0, R_FORCE, &spec->model.F_sum_N);
    if (!parts) {
        jr_fail(c, "resistance", "is empty; give F_sum_N or the parts of Eq. (2)");
        return 0;
    }
    vds_resistance *res = &spec->resistance;
    spec->resistance_from_parts = 1;
    if (!jr_number(c, r, "resistance", "rolling_resistance_coefficient", 0, 0, R_F_R,
                   &res->rolling_resistance_coefficient) ||
        !jr_number(c, r, "resistance", "drawbar_pull_N", 0, 0, R_FORCE, &res->drawbar_pull_N) ||
        !jr_number(c, r, "resistance", "acceleration_m_s2", 0, 0, R_ACCEL,
                   &res->acceleration_m_s2) ||
        !jr_number(c, r, "resistance", "air_drag_N", 0, 0, R_DRAG, &res->air_drag_N) ||
        !jr_number(c, r, "resistance", "grade_deg", 0, 0, R_GRADE, &res->grade_deg))
        return 0;
    /* Eq. (2): the parts may add up to more than one part's range allows */
    const double F = vds_resistance_total(res, spec->mass_kg, spec->g_m_s2,
                                          vds_vehicle_sum_R_z(&spec->model));
    if (!(fabs(F) <= 1e9)) {
        char fs[32];
        jr_shortest(fs, sizeof fs, F);
        jr_fail(c, "resistance", "the parts of Eq. (2) add up to F_sum = %s N; allowed: "
                "-1e9 <= F_sum <= 1e9 N", fs);
        return 0;
    }
    spec->model.F_sum_N = F;
    return 1;
}

static int read_geometry(jr_ctx *c, const cJSON *g, vds_vehicle_spec *spec)
{
    static const char *const keys[] = {"tread_m", "wheelbase_m", "cornering_stiffness_N_rad",
                                       "axle_x_m", NULL};
    vds_geometry *geo = &spec->geometry;
    if (!cJSON_IsObject(g)) {
        jr_fail(c, "geometry", "must be an object with tread_m, wheelbase_m, "
                               "cornering_stiffness_N_rad, axle_x_m");
        return 0;
    }
    if (!jr_known_keys(c, g, "geometry", keys) ||
        !jr_number(c, g, "geometry", "tread_m", 0, 0, R_TREAD, &geo->tread_m) ||
        !jr_number(c, g, "geometry", "wheelbase_m", 0, 0, R_WHEELBASE, &geo->wheelbase_m) ||
        !jr_number(c, g, "geometry", "cornering_stiffness_N_rad", 0, 0, R_C_ALPHA,
                   &geo->cornering_stiffness_N_rad))
        return 0;
    const cJSON *ax = cJSON_GetObjectItemCaseSensitive(g, "axle_x_m");
    if (!ax)
        return 1;
    const int na = geo->n_axles;
    if (!cJSON_IsArray(ax) || cJSON_GetArraySize(ax) != na) {
        jr_fail(c, "geometry.axle_x_m", "must be an array of %d numbers, one per axle (the "
                                         "vehicle's wheels name axles 1 to %d)", na, na);
        return 0;
    }
    /* axle 1 at 0, each axle at or behind the one before, the last one 0.1 to 50 m behind */
    for (int a = 0; a < na; ++a) {
        char p[64];
        snprintf(p, sizeof p, "geometry.axle_x_m[%d]", a);
        double lo = a == 0 ? 0.0 : geo->axle_x_m[a - 1], hi = a == 0 ? 0.0 : AXLE_X_MAX_M;
        if (a > 0 && a == na - 1)
            lo = fmax(lo, AXLE_X_MIN_LAST_M);
        if (!jr_number_value(c, cJSON_GetArrayItem(ax, a), p, lo, 0, hi, 0, &geo->axle_x_m[a]))
            return 0;
    }
    geo->axle_x_given = 1;
    const double last = geo->axle_x_m[na - 1];
    if (geo->wheelbase_m > 0.0 && fabs(geo->wheelbase_m - last) > 1e-9 * geo->wheelbase_m) {
        char ws[32], ls[32];
        jr_shortest(ws, sizeof ws, geo->wheelbase_m);
        jr_shortest(ls, sizeof ls, last);
        jr_fail(c, "geometry.wheelbase_m", "value %s differs from the last axle_x_m, %s; "
                "allowed: equal, or leave wheelbase_m out", ws, ls);
        return 0;
    }
    geo->wheelbase_m = last;
    return 1;
}

/* The sensors section: every key optional, the defaults of vds_vehicle_spec_init otherwise. */
static int read_sensors(jr_ctx *c, const cJSON *o, vds_vehicle_spec *spec)
{
    static const char *const keys[] = {"encoder_counts_per_rev", "encoder_rate_hz",
                                       "torque_noise_rel", "torque_bias_rel",
                                       "imu_accel_noise_m_s2", "imu_accel_bias_m_s2",
                                       "imu_yaw_noise_rad_s", "ground_rate_hz",
                                       "ground_noise_m_s", "ground_latency_s", NULL};
    vds_sensors *z = &spec->sensors;
    if (!cJSON_IsObject(o)) {
        jr_fail(c, "sensors", "must be an object (docs/vehicle-file.md)");
        return 0;
    }
    return jr_known_keys(c, o, "sensors", keys) &&
           jr_number(c, o, "sensors", "encoder_counts_per_rev", 0, z->encoder_counts_per_rev,
                     1.0, 0, 1e7, 0, &z->encoder_counts_per_rev) &&
           jr_number(c, o, "sensors", "encoder_rate_hz", 0, z->encoder_rate_hz, 1.0, 0, 1e6, 0,
                     &z->encoder_rate_hz) &&
           jr_number(c, o, "sensors", "torque_noise_rel", 0, z->torque_noise_rel, 0.0, 0, 1.0, 0,
                     &z->torque_noise_rel) &&
           jr_number(c, o, "sensors", "torque_bias_rel", 0, z->torque_bias_rel, 0.0, 0, 1.0, 0,
                     &z->torque_bias_rel) &&
           jr_number(c, o, "sensors", "imu_accel_noise_m_s2", 0, z->imu_accel_noise_m_s2, 0.0, 0,
                     10.0, 0, &z->imu_accel_noise_m_s2) &&
           jr_number(c, o, "sensors", "imu_accel_bias_m_s2", 0, z->imu_accel_bias_m_s2, 0.0, 0,
                     10.0, 0, &z->imu_accel_bias_m_s2) &&
           jr_number(c, o, "sensors", "imu_yaw_noise_rad_s", 0, z->imu_yaw_noise_rad_s, 0.0, 0,
                     1.0, 0, &z->imu_yaw_noise_rad_s) &&
           jr_number(c, o, "sensors", "ground_rate_hz", 0, z->ground_rate_hz, 0.01, 0, 1e4, 0,
                     &z->ground_rate_hz) &&
           jr_number(c, o, "sensors", "ground_noise_m_s", 0, z->ground_noise_m_s, 0.0, 0, 10.0, 0,
                     &z->ground_noise_m_s) &&
           jr_number(c, o, "sensors", "ground_latency_s", 0, z->ground_latency_s, 0.0, 0, 10.0, 0,
                     &z->ground_latency_s);
}

static int read_dynamics(jr_ctx *c, const cJSON *o, vds_vehicle_spec *spec)
{
    static const char *const keys[] = {"h_cg_m", "yaw_inertia_kg_m2", "wheel_inertia_kg_m2",
                                       "sigma_x_m", "sigma_y_m", "motor_time_constant_s",
                                       "torque_bias_ratio", NULL};
    vds_dynamics *d = &spec->dynamics;
    if (!cJSON_IsObject(o)) {
        jr_fail(c, "dynamics", "must be an object (docs/vehicle-file.md)");
        return 0;
    }
    return jr_known_keys(c, o, "dynamics", keys) &&
           jr_number(c, o, "dynamics", "h_cg_m", 0, 0, R_H_CG, &d->h_cg_m) &&
           jr_number(c, o, "dynamics", "yaw_inertia_kg_m2", 0, 0, R_I_Z, &d->yaw_inertia_kg_m2) &&
           jr_number(c, o, "dynamics", "wheel_inertia_kg_m2", 0, 0, R_J,
                     &d->wheel_inertia_kg_m2) &&
           jr_number(c, o, "dynamics", "sigma_x_m", 0, 0, R_SIGMA, &d->sigma_x_m) &&
           jr_number(c, o, "dynamics", "sigma_y_m", 0, 0, R_SIGMA, &d->sigma_y_m) &&
           jr_number(c, o, "dynamics", "motor_time_constant_s", 0, 0, R_TAU,
                     &d->motor_time_constant_s) &&
           jr_number(c, o, "dynamics", "torque_bias_ratio", 0, 0, R_TBR, &d->torque_bias_ratio);
}

/* omega_0 or V_a* (Eq. 21: V_a* = omega_0 r_a*^0), exactly one of them. Within the ranges of
 * r0_m and u_fd, r_a*^0 is 1e-5 to 1e3 m, so the other one is finite and positive. */
static int read_speed(jr_ctx *c, const cJSON *root, int has_V, vds_vehicle_spec *spec)
{
    vds_vehicle *veh = &spec->model;
    if (has_V) {
        if (!jr_number(c, root, "", "V_a_star_m_s", 1, 0, R_V_A_STAR, &spec->V_a_star_m_s))
            return 0;
        spec->speed_from_V_a_star = 1;
        veh->omega0_rad_s = vds_omega0_for_V_a_star(veh, spec->V_a_star_m_s);
        return 1;
    }
    if (!jr_number(c, root, "", "omega_0_rad_s", 1, 0, R_OMEGA0, &veh->omega0_rad_s))
        return 0;
    spec->V_a_star_m_s = veh->omega0_rad_s * vds_rolling_radius_base(veh);
    return 1;
}

static int read_vehicle(jr_ctx *c, const cJSON *root, vds_vehicle_spec *spec)
{
    static const char *const keys[] = {"name",          "mass_kg",    "g_m_s2", "u_fd",
                                       "V_a_star_m_s",  "omega_0_rad_s", "resistance",
                                       "geometry",      "dynamics",   "sensors",    "wheels",     NULL};
    if (!cJSON_IsObject(root)) {
        jr_fail(c, "(top level)", "must be a JSON object describing a vehicle");
        return 0;
    }
    vds_vehicle *veh = &spec->model;
    if (!jr_known_keys(c, root, "", keys) ||
        !jr_name(c, root, "", "name", 0, "unnamed", JR_TITLE, spec->name, sizeof spec->name) ||
        !jr_number(c, root, "", "mass_kg", 1, 0, R_MASS, &spec->mass_kg) ||
        !jr_number(c, root, "", "g_m_s2", 0, 9.81, R_G, &spec->g_m_s2) ||
        !jr_number(c, root, "", "u_fd", 1, 0, R_U_FD, &veh->u_fd))
        return 0;

    const cJSON *wheels = cJSON_GetObjectItemCaseSensitive(root, "wheels");
    if (!wheels) {
        jr_fail(c, "wheels", "missing; an array of 2 to %d wheels is required", VDS_MAX_WHEELS);
        return 0;
    }
    const int nw = cJSON_IsArray(wheels) ? cJSON_GetArraySize(wheels) : -1;
    if (nw < 2 || nw > VDS_MAX_WHEELS) {
        if (nw < 0)
            jr_fail(c, "wheels", "is not an array; an array of 2 to %d wheels is required",
                    VDS_MAX_WHEELS);
        else
            jr_fail(c, "wheels", "has %d wheels; allowed: 2 to %d", nw, VDS_MAX_WHEELS);
        return 0;
    }
    veh->n = (size_t)nw;
    for (int i = 0; i < nw; ++i) {
        char p[64];
        snprintf(p, sizeof p, "wheels[%d]", i);
        if (!read_wheel(c, cJSON_GetArrayItem(wheels, i), p, &veh->wheel[i], &spec->info[i]))
            return 0;
        for (int j = 0; j < i; ++j)
            if (strcmp(spec->info[i].name, spec->info[j].name) == 0) {
                char q[80];
                snprintf(q, sizeof q, "%s.name", p);
                jr_fail(c, q, "value \"%s\" repeats wheels[%d].name; allowed: unique names",
                        spec->info[i].name, j); /* a checked name: nothing to escape */
                return 0;
            }
    }

    const cJSON *res = cJSON_GetObjectItemCaseSensitive(root, "resistance");
    if (!res) {
        jr_fail(c, "resistance", "missing; give {\"F_sum_N\": ...} or the parts of Eq. (2)");
        return 0;
    }
    if (!read_resistance(c, res, spec))
        return 0;

    const int has_V = cJSON_GetObjectItemCaseSensitive(root, "V_a_star_m_s") != NULL;
    const int has_w = cJSON_GetObjectItemCaseSensitive(root, "omega_0_rad_s") != NULL;
    if (has_V == has_w) {
        jr_fail(c, "V_a_star_m_s", "%s; allowed: exactly one of V_a_star_m_s and omega_0_rad_s",
                has_V ? "given together with omega_0_rad_s" : "missing, and so is omega_0_rad_s");
        return 0;
    }
    if (!read_speed(c, root, has_V, spec))
        return 0;

    vds_vehicle_finish_geometry(spec); /* n_axles, needed by axle_x_m */
    const cJSON *geo = cJSON_GetObjectItemCaseSensitive(root, "geometry");
    if (geo && !read_geometry(c, geo, spec))
        return 0;
    vds_vehicle_finish_geometry(spec);
    const cJSON *dyn = cJSON_GetObjectItemCaseSensitive(root, "dynamics");
    if (dyn && !read_dynamics(c, dyn, spec))
        return 0;
    const cJSON *sen = cJSON_GetObjectItemCaseSensitive(root, "sensors");
    if (sen && !read_sensors(c, sen, spec))
        return 0;
    const vds_status st = vds_vehicle_spec_check(spec);
    if (st != VDS_OK) /* the checks above cover it: a failure here is a bug of the reader */
        jr_fail(c, "(vehicle)", "passes the reader's checks but not vds_vehicle_spec_check (%s); "
                "please report this as a bug", vds_status_name(st));
    return st == VDS_OK;
}

vds_status vds_vehicle_parse_buffer(const char *text, size_t len, const char *source,
                                    vds_vehicle_spec *spec, char *err)
{
    if (!text || !source || !spec || !err) {
        if (err)
            snprintf(err, VDS_ERRMSG_LEN, "vds_vehicle_parse: a NULL argument");
        return VDS_ERR_INVALID;
    }
    vds_vehicle_spec_init(spec);
    jr_ctx c;
    jr_init(&c, source, err);
    cJSON *root;
    const vds_status st = jr_parse(&c, text, len, &root);
    if (st != VDS_OK)
        return st;
    const int ok = read_vehicle(&c, root, spec);
    cJSON_Delete(root);
    if (!ok)
        vds_vehicle_spec_init(spec); /* nothing half-read */
    return ok ? VDS_OK : VDS_ERR_INPUT;
}

vds_status vds_vehicle_parse(const char *text, const char *source, vds_vehicle_spec *spec,
                             char *err)
{
    return vds_vehicle_parse_buffer(text, text ? strlen(text) : 0, source, spec, err);
}

vds_status vds_vehicle_read_file(const char *path, vds_vehicle_spec *spec, char *err)
{
    if (!path || !spec || !err) {
        if (err)
            snprintf(err, VDS_ERRMSG_LEN, "vds_vehicle_read_file: a NULL argument");
        return VDS_ERR_INVALID;
    }
    vds_vehicle_spec_init(spec);
    char *text;
    size_t len;
    vds_status st = input_file_read(path, VDS_INPUT_FILE_MAX_BYTES, &text, &len, err);
    if (st != VDS_OK)
        return st;
    st = vds_vehicle_parse_buffer(text, len, path, spec, err);
    free(text);
    return st;
}
