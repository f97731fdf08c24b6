/*
 * The vehicle type's helpers and the built-in presets (vehicle.h).
 */
#include "vds/vehicle.h"

#include <math.h>
#include <string.h>

/* strcmp without the C library (the core links libm and memory copies only). */
static int same_text(const char *a, const char *b)
{
    while (*a && *a == *b) {
        ++a;
        ++b;
    }
    return *a == *b;
}

const char *vds_side_name(vds_side side)
{
    switch (side) {
    case VDS_SIDE_LEFT: return "left";
    case VDS_SIDE_RIGHT: return "right";
    case VDS_SIDE_CENTER: return "center";
    }
    return NULL;
}

vds_status vds_side_parse(const char *name, vds_side *side)
{
    static const vds_side all[] = {VDS_SIDE_LEFT, VDS_SIDE_RIGHT, VDS_SIDE_CENTER};
    if (!name || !side)
        return VDS_ERR_INVALID;
    for (size_t k = 0; k < sizeof all / sizeof all[0]; ++k)
        if (same_text(name, vds_side_name(all[k]))) {
            *side = all[k];
            return VDS_OK;
        }
    return VDS_ERR_UNKNOWN_NAME;
}

#define SENSORS_DEFAULT                                                                     \
    {.encoder_counts_per_rev = 1024.0, .encoder_rate_hz = 1000.0, .torque_noise_rel = 0.03,    \
     .torque_bias_rel = 0.02, .imu_accel_noise_m_s2 = 0.05, .imu_accel_bias_m_s2 = 0.02,       \
     .imu_yaw_noise_rad_s = 0.002, .ground_rate_hz = 10.0, .ground_noise_m_s = 0.05,           \
     .ground_latency_s = 0.1}

vds_sensors vds_sensors_default(void)
{
    const vds_sensors s = SENSORS_DEFAULT;
    return s;
}

void vds_vehicle_spec_init(vds_vehicle_spec *spec)
{
    memset(spec, 0, sizeof *spec);
    spec->g_m_s2 = 9.81;
    spec->sensors = vds_sensors_default();
    for (size_t i = 0; i < VDS_MAX_WHEELS; ++i) {
        spec->info[i].T_max_N_m = HUGE_VAL;
        spec->info[i].omega_max_rad_s = HUGE_VAL;
        spec->info[i].P_max_W = HUGE_VAL;
    }
}

double vds_vehicle_sum_R_z(const vds_vehicle *veh)
{
    double s = 0.0;
    for (size_t i = 0; i < veh->n; ++i)
        s += veh->wheel[i].traction.R_z_N;
    return s;
}

void vds_vehicle_finish_geometry(vds_vehicle_spec *spec)
{
    vds_geometry *g = &spec->geometry;
    g->n_axles = 0;
    for (size_t i = 0; i < spec->model.n; ++i)
        if (spec->info[i].axle > g->n_axles)
            g->n_axles = spec->info[i].axle;
    if (g->axle_x_given)
        return;
    for (int a = 0; a < VDS_MAX_AXLES; ++a)
        g->axle_x_m[a] = 0.0;
    /* evenly spaced over the wheelbase: [0, l] for two axles (the paper's 4x4) */
    for (int a = 1; a < g->n_axles; ++a)
        g->axle_x_m[a] = g->wheelbase_m * (double)a / (double)(g->n_axles - 1);
}

static int nonneg_finite(double v) { return isfinite(v) && v >= 0.0; }

vds_status vds_vehicle_spec_check(const vds_vehicle_spec *spec)
{
    if (!spec)
        return VDS_ERR_INVALID;
    const vds_status st = vds_vehicle_check(&spec->model);
    if (st != VDS_OK)
        return st;
    if (!(spec->mass_kg > 0.0) || !isfinite(spec->mass_kg) || !(spec->g_m_s2 > 0.0) ||
        !isfinite(spec->g_m_s2))
        return VDS_ERR_INVALID;
    const vds_geometry *g = &spec->geometry;
    if (!nonneg_finite(g->tread_m) || !nonneg_finite(g->wheelbase_m) ||
        !nonneg_finite(g->cornering_stiffness_N_rad) || g->n_axles < 1 ||
        g->n_axles > VDS_MAX_AXLES)
        return VDS_ERR_INVALID;
    for (int a = 0; a < g->n_axles; ++a)
        if (!nonneg_finite(g->axle_x_m[a]) || (a > 0 && g->axle_x_m[a] < g->axle_x_m[a - 1]) ||
            (a == 0 && g->axle_x_m[0] != 0.0))
            return VDS_ERR_INVALID;
    const vds_dynamics *d = &spec->dynamics;
    if (!nonneg_finite(d->h_cg_m) || !nonneg_finite(d->yaw_inertia_kg_m2) ||
        !nonneg_finite(d->wheel_inertia_kg_m2) || !nonneg_finite(d->sigma_x_m) ||
        !nonneg_finite(d->sigma_y_m) || !nonneg_finite(d->motor_time_constant_s) ||
        !nonneg_finite(d->torque_bias_ratio) ||
        (d->torque_bias_ratio != 0.0 && d->torque_bias_ratio < 1.0))
        return VDS_ERR_INVALID;
    const vds_sensors *z = &spec->sensors;
    if (!(z->encoder_counts_per_rev >= 1.0) || !(z->encoder_rate_hz > 0.0) ||
        !nonneg_finite(z->torque_noise_rel) || !nonneg_finite(z->torque_bias_rel) ||
        !nonneg_finite(z->imu_accel_noise_m_s2) || !nonneg_finite(z->imu_accel_bias_m_s2) ||
        !nonneg_finite(z->imu_yaw_noise_rad_s) || !(z->ground_rate_hz > 0.0) ||
        !nonneg_finite(z->ground_noise_m_s) || !nonneg_finite(z->ground_latency_s) ||
        !isfinite(z->encoder_counts_per_rev) || !isfinite(z->encoder_rate_hz) ||
        !isfinite(z->ground_rate_hz))
        return VDS_ERR_INVALID;
    for (size_t i = 0; i < spec->model.n; ++i) {
        const vds_wheel_info *w = &spec->info[i];
        if (w->axle < 1 || w->axle > g->n_axles || !vds_side_name(w->side) ||
            !(w->T_max_N_m > 0.0) || !(w->omega_max_rad_s > 0.0) || !(w->P_max_W > 0.0) ||
            w->name[0] == '\0' || w->name[sizeof w->name - 1] != '\0')
            return VDS_ERR_INVALID;
    }
    return VDS_OK;
}

int vds_vehicle_wheel_at(const vds_vehicle_spec *spec, int axle, vds_side side)
{
    for (size_t i = 0; i < spec->model.n; ++i)
        if (spec->info[i].axle == axle && spec->info[i].side == side)
            return (int)i;
    return -1;
}

/* ---- presets -------------------------------------------------------------------------------- */

/*
 * paper-4x4: the reference vehicle (docs/model.md, "The paper's vehicle"): the paper's mass and
 * final drive, the fitted loads, k, F_sum and front radius that reproduce its Table 2 and Case
 * I/II numbers, the V_a* of its Tables 3-4, the geometry of Eq. (31), and the time-domain
 * parameters of docs/dynamics.md (engineering estimates, not from the paper). Like the paper's
 * study it has no motor limits. paper-4x4-ev is the same vehicle with the motors of
 * docs/dynamics.md (4000 N m, 60 rad/s, 60 kW per wheel). data/paper-4x4.json and
 * data/paper-4x4-ev.json are the same vehicles as files; a test checks that they agree.
 */
#define P4_R_FRONT 0.5037457
#define P4_R_REAR 0.5
#define P4_K 2.9e5
#define P4_U_FD 4.3
#define P4_V_A_STAR 4.4705
/* omega_0 = V_a* / r_a*^0 with r_a*^0 of Eq. (27), summed in wheel order as the model does */
#define P4_OMEGA0                                                                           \
    (P4_V_A_STAR / ((P4_K * P4_R_FRONT + P4_K * P4_R_FRONT + P4_K * P4_R_REAR +             \
                     P4_K * P4_R_REAR) / (P4_U_FD * (P4_K + P4_K + P4_K + P4_K))))
#define P4_WHEEL(r, R_z)                                                                    \
    { .r0_m = (r), .K_x_N = P4_K,                                                           \
      .traction = {.law = VDS_TRACTION_EXPONENTIAL, .mu_px = 0.5, .R_z_N = (R_z), .k = 4.79915402} }
#define P4_INFO(nm, ax, sd, T, w, P)                                                        \
    { .name = nm, .axle = (ax), .side = (sd), .T_max_N_m = (T), .omega_max_rad_s = (w),       \
      .P_max_W = (P) }
#define P4_NONE {.T_max_N_m = INFINITY, .omega_max_rad_s = INFINITY, .P_max_W = INFINITY}
#define P4_SPEC(nm, T, w, P)                                                                \
    {                                                                                       \
        .name = nm, .mass_kg = 8663.0, .g_m_s2 = 9.81,                                      \
        .model = {.n = 4,                                                                   \
                  .wheel = {P4_WHEEL(P4_R_FRONT, 16364.274), P4_WHEEL(P4_R_FRONT, 16364.274), \
                            P4_WHEEL(P4_R_REAR, 26127.741), P4_WHEEL(P4_R_REAR, 26127.741)}, \
                  .u_fd = P4_U_FD, .omega0_rad_s = P4_OMEGA0, .F_sum_N = 13828.239},          \
        .speed_from_V_a_star = 1, .V_a_star_m_s = P4_V_A_STAR,                              \
        .geometry = {.tread_m = 2.0, .wheelbase_m = 3.9, .cornering_stiffness_N_rad = 179000.0, \
                     .n_axles = 2, .axle_x_given = 0, .axle_x_m = {0.0, 3.9}},              \
        .dynamics = {.h_cg_m = 1.1, .yaw_inertia_kg_m2 = 14000.0, .wheel_inertia_kg_m2 = 12.0, \
                     .sigma_x_m = 0.4, .sigma_y_m = 0.6, .motor_time_constant_s = 0.005,     \
                     .torque_bias_ratio = 2.5},                                             \
        .sensors = SENSORS_DEFAULT,                                                         \
        .info = {P4_INFO("FL", 1, VDS_SIDE_LEFT, T, w, P),                                  \
                 P4_INFO("FR", 1, VDS_SIDE_RIGHT, T, w, P),                                 \
                 P4_INFO("RL", 2, VDS_SIDE_LEFT, T, w, P),                                  \
                 P4_INFO("RR", 2, VDS_SIDE_RIGHT, T, w, P), P4_NONE, P4_NONE, P4_NONE,      \
                 P4_NONE, P4_NONE, P4_NONE, P4_NONE, P4_NONE, P4_NONE, P4_NONE, P4_NONE,    \
                 P4_NONE},                                                                  \
    }

static const vds_vehicle_spec paper_4x4 = P4_SPEC("paper-4x4", INFINITY, INFINITY, INFINITY);
static const vds_vehicle_spec paper_4x4_ev = P4_SPEC("paper-4x4-ev", 4000.0, 60.0, 60000.0);

/* No table of pointers: it would be relocated data, and the core has none (core_is_libm_only). */
vds_status vds_vehicle_preset(const char *name, vds_vehicle_spec *spec)
{
    if (!name || !spec)
        return VDS_ERR_INVALID;
    if (same_text(name, "paper-4x4")) {
        *spec = paper_4x4;
        return VDS_OK;
    }
    if (same_text(name, "paper-4x4-ev")) {
        *spec = paper_4x4_ev;
        return VDS_OK;
    }
    return VDS_ERR_UNKNOWN_NAME;
}

const char *vds_vehicle_preset_names(void) { return "paper-4x4, paper-4x4-ev"; }
