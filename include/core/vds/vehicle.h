/**
 * @file vehicle.h
 * @brief The vehicle as the whole library sees it: the model's wheels (model.h) plus names,
 *        axles and sides, motor limits, geometry and the parameters of the time-domain vehicle;
 *        and the built-in presets as static initializers.
 *
 * The file reader (vehicle_file.h, libvds) only parses JSON into this type; everything that
 * needs a vehicle (the optimizer's problem set-up, the controller, the simulation, the sweeps)
 * takes it from here, so a program that links only libvds-core can use the paper's vehicle.
 *
 * Units are SI and in the field names. A field documented "0 = not given" is optional in
 * vehicle files; its users say what they do without it.
 *
 * Real-time core: libm only, no allocation, no mutable global state.
 */
#ifndef VDS_VEHICLE_H
#define VDS_VEHICLE_H

#include <stddef.h>

#include "vds/model.h"
#include "vds/status.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Largest number of axles (axle numbers run 1 .. VDS_MAX_AXLES). */
#define VDS_MAX_AXLES VDS_MAX_WHEELS

/** Which side of its axle a wheel is on. */
typedef enum {
    VDS_SIDE_LEFT = 0,
    VDS_SIDE_RIGHT = 1,
    VDS_SIDE_CENTER = 2 /**< an axle-equivalent wheel (the paper's Fig. 1) */
} vds_side;

/** "left", "right", "center"; NULL for other values. */
const char *vds_side_name(vds_side side);
/** Parses a side name; VDS_OK or VDS_ERR_UNKNOWN_NAME. */
vds_status vds_side_parse(const char *name, vds_side *side);

/** What the model itself does not need of a wheel: names, place and motor limits. */
typedef struct {
    char name[32];          /**< e.g. "FL"; characters [A-Za-z0-9_.-] (docs/vehicle-file.md) */
    int axle;               /**< axle number, 1 = first (front) axle */
    vds_side side;
    double T_max_N_m;       /**< motor torque limit at the wheel [N m]; HUGE_VAL = none */
    double omega_max_rad_s; /**< motor speed limit at the wheel [rad/s]; HUGE_VAL = none */
    double P_max_W;         /**< motor driving-power limit [W]; HUGE_VAL = none */
} vds_wheel_info;

/** Geometry: Eq. (31), terrain timing of every axle and the time-domain vehicle. */
typedef struct {
    double tread_m;                   /**< B_t [m], Eq. (31); 0 = not given */
    double wheelbase_m;               /**< l_2 [m]: first to last axle; 0 = not given */
    double cornering_stiffness_N_rad; /**< C_alpha per tyre [N/rad], Eq. (31); 0 = not given */
    int n_axles;                      /**< highest axle number of the wheels */
    int axle_x_given;                 /**< 1: axle_x_m from the file; 0: the default below */
    /** Distance of each axle behind the first [m], axle_x_m[0] = 0. Default: two axles
     *  [0, wheelbase]; more axles evenly spaced over the wheelbase; 0 without a wheelbase. */
    double axle_x_m[VDS_MAX_AXLES];
} vds_geometry;

/** Parameters of the time-domain vehicle (vds drive); 0 = not given. */
typedef struct {
    double h_cg_m;                 /**< height of the centre of mass [m] (load transfer) */
    double yaw_inertia_kg_m2;      /**< I_z [kg m^2] */
    double wheel_inertia_kg_m2;    /**< J per wheel, wheel plus reflected rotor [kg m^2] */
    double sigma_x_m;              /**< longitudinal relaxation length [m] */
    double sigma_y_m;              /**< lateral relaxation length [m] */
    double motor_time_constant_s;  /**< first-order torque lag of each motor [s] */
    double torque_bias_ratio;      /**< limited-slip (Torsen) differentials [-], >= 1 */
} vds_dynamics;

/** The sensors of a vehicle computer (vds drive's estimated VDS; docs/estimation.md). Files
 *  without a `sensors` section get the defaults of vds_vehicle_spec_init, listed here. */
typedef struct {
    double encoder_counts_per_rev; /**< wheel encoders, counts per revolution (1024) */
    double encoder_rate_hz;        /**< encoder sampling (1000) */
    double torque_noise_rel;       /**< motor torque from current: noise, relative 1 sigma (0.03) */
    double torque_bias_rel;        /**< and a bias per motor, drawn within +- this (0.02) */
    double imu_accel_noise_m_s2;   /**< a_x, a_y noise (0.05) */
    double imu_accel_bias_m_s2;    /**< a_x, a_y bias (0.02) */
    double imu_yaw_noise_rad_s;    /**< yaw-rate noise (0.002) */
    double ground_rate_hz;         /**< ground speed (GNSS or radar) rate (10) */
    double ground_noise_m_s;       /**< its noise (0.05) */
    double ground_latency_s;       /**< its latency (0.1) */
} vds_sensors;

/** A vehicle: the model's wheels and everything else a user gives. */
typedef struct {
    char name[64];              /**< characters [A-Za-z0-9 _.,()+-] (docs/vehicle-file.md) */
    double mass_kg;
    double g_m_s2;
    vds_vehicle model;          /**< u_fd, omega_0, F_sum and the wheels (Eqs. 3-30) */
    int speed_from_V_a_star;    /**< 1: omega_0 was derived from V_a* */
    double V_a_star_m_s;        /**< as given, or derived from omega_0 */
    int resistance_from_parts;  /**< 1: F_sum from Eq. (2) parts */
    vds_resistance resistance;  /**< the parts, when given */
    vds_geometry geometry;
    vds_dynamics dynamics;
    vds_sensors sensors;
    vds_wheel_info info[VDS_MAX_WHEELS];
} vds_vehicle_spec;

/** The sensors' defaults (the table above). */
vds_sensors vds_sensors_default(void);

/** An empty vehicle: zeros, no motor limits (HUGE_VAL), g = 9.81, the default sensors. */
void vds_vehicle_spec_init(vds_vehicle_spec *spec);

/**
 * Fills spec with a built-in preset (a copy of a static initializer).
 * @return VDS_OK, VDS_ERR_INVALID for NULL pointers, VDS_ERR_UNKNOWN_NAME for another name.
 */
vds_status vds_vehicle_preset(const char *name, vds_vehicle_spec *spec);

/** Comma-separated names of the built-in presets ("paper-4x4"). */
const char *vds_vehicle_preset_names(void);

/** Sum of the normal loads R_z [N] of the wheels. */
double vds_vehicle_sum_R_z(const vds_vehicle *veh);

/** Fills geometry.n_axles and, unless geometry.axle_x_given, the default axle_x_m. */
void vds_vehicle_finish_geometry(vds_vehicle_spec *spec);

/**
 * Checks the parts of a spec the model check (vds_vehicle_check) does not see: axles in
 * 1 .. VDS_MAX_AXLES, sides, motor limits > 0, geometry and dynamics >= 0 and finite, axle
 * positions non-decreasing. Returns VDS_OK or VDS_ERR_INVALID (or the model's status).
 */
vds_status vds_vehicle_spec_check(const vds_vehicle_spec *spec);

/** The wheel on axle `axle` and side `side`, or -1. */
int vds_vehicle_wheel_at(const vds_vehicle_spec *spec, int axle, vds_side side);

#ifdef __cplusplus
}
#endif
#endif
