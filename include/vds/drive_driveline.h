/**
 * @file drive_driveline.h
 * @brief The per-step driveline interface of the time-domain vehicle, and the registry of the
 *        drivelines that implement it.
 *
 * A driveline is a layout (one motor per wheel, or one central motor through a tree of
 * differentials with a torque bias ratio: drive_differential.h) and a controller called every
 * plant step. The controller sees the true plant (vds_drive_view: state, soil, motor torques,
 * the mission's demand) and returns motor torque commands and brake torques; the run applies
 * the motors' lag and limits (drive_motor.h) and steps the plant. What a driveline uses of the
 * view is its own business: the baselines use wheel speeds and kinematic slips, `vds-oracle`
 * the true soil; an estimator-based driveline would keep its own sensor models (seeded from
 * setup->seed) and use only what they give. Controllers keep their own rates (counters in
 * their state; every period is a whole number of plant steps, docs/dynamics.md "Rates").
 *
 * Adding a driveline: one source file with a vds_driveline value and one entry in the table of
 * drivelines.c.
 *
 * Not part of the real-time core.
 */
#ifndef VDS_DRIVE_DRIVELINE_H
#define VDS_DRIVE_DRIVELINE_H

#include "vds/drive_motor.h"
#include "vds/drive_plant.h"
#include "vds/optimize.h"

#ifdef __cplusplus
extern "C" {
#endif

/** What a mission holds equal (docs/dynamics.md, "Modes"). */
typedef enum {
    VDS_DRIVE_FIXED_OMEGA0 = 0, /**< transfer-case speed omega_0 held, resistance F_sum */
    VDS_DRIVE_SPEED = 1,        /**< a driver holds the vehicle speed */
    VDS_DRIVE_POWER = 2         /**< a driver holds the motors' total power */
} vds_drive_mode;

/** "fixed-omega0", "speed", "power"; "unknown" for any other value. */
const char *vds_drive_mode_name(vds_drive_mode mode);

/** The vds driveline's largest sense-to-actuate latency [s] (its queue holds 50 periods). */
#define VDS_DRIVE_LATENCY_MAX_S 0.5

/** Settings of the drivelines' controllers; vds_drive_params_default gives the documented ones. */
typedef struct {
    double speed_loop_rate_hz;       /**< motor speed loops (inverters); 1000 */
    double speed_loop_bandwidth_hz;  /**< their bandwidth; 30 */
    double slip_threshold;           /**< tcs and ev-slip act above this kinematic slip; 0.20 */
    double tcs_response_s;           /**< tcs: delay from slip to brake action; 0.110 */
    double ev_slip_response_s;       /**< ev-slip: delay from slip to torque cut; 0.010 */
    double brake_max_N_m;            /**< tcs: largest brake torque per wheel; 10000 */
    double vds_rate_hz;              /**< vds-oracle, vds: control rate; 100 */
    double latency_s;                /**< vds: sense-to-actuate latency [s]; 0.010, at most
                                          VDS_DRIVE_LATENCY_MAX_S */
    int vds_norm_auto;               /**< 1: ratio-sum in fixed-omega0, power otherwise */
    vds_normalization vds_norm;      /**< used when vds_norm_auto is 0 */
} vds_drive_params;

vds_drive_params vds_drive_params_default(void);

/** The mission's demand, from the driver (drive_driver.h). */
typedef struct {
    double omega0_rad_s; /**< transfer-case speed asked for [rad/s] */
    double power_W;      /**< power asked for [W] (the VDS's power normalization) */
} vds_drive_demand;

/** Fixed for a run. */
typedef struct {
    const vds_vehicle_spec *veh;
    const vds_plant *plant;
    vds_drive_mode mode;
    const vds_drive_params *params;
    double dt_s;
    unsigned long seed;                   /**< for drivelines with random parts (sensors) */
    double T_wheel0_N_m[VDS_MAX_WHEELS];  /**< wheel torques of the initial state */
    double V0_m_s;                        /**< vehicle speed of the initial state [m/s] */
} vds_drive_setup;

/** Set by a driveline's init. */
typedef struct {
    int individual_motors;     /**< 1: one motor per wheel; 0: central motor and differentials */
    double torque_bias_ratio;  /**< differentials: 1 open, > 1 torque-biasing, HUGE_VAL locked */
} vds_drive_layout;

/** What a driveline sees each step: the true plant. */
typedef struct {
    const vds_plant_state *state;
    const vds_plant_soil *soil;
    double motor_torque_N_m[VDS_MAX_WHEELS]; /**< actual (lagged) torques; [0] the central motor */
    double omega_root_rad_s;                 /**< mean wheel speed (the tree's input) */
    vds_drive_demand demand;
    long step;                               /**< plant steps so far */
} vds_drive_view;

/** What it returns. */
typedef struct {
    double torque_cmd_N_m[VDS_MAX_WHEELS];   /**< per wheel, or [0] for the central motor */
    double brake_N_m[VDS_MAX_WHEELS];        /**< >= 0 */
} vds_drive_command;

/** A named number a driveline reports beside the common metrics (JSON: drivelines.NAME.extra). */
typedef struct {
    char name[48];
    double value;
} vds_drive_extra;

#define VDS_DRIVE_MAX_EXTRAS 32

typedef struct {
    const char *name;     /**< [a-z0-9-] */
    const char *summary;  /**< one line for --help and the docs */
    size_t state_size;    /**< bytes of its state (zeroed before init) */
    vds_status (*init)(void *state, const vds_drive_setup *setup, vds_drive_layout *layout,
                       char *err);
    void (*step)(void *state, const vds_drive_view *view, vds_drive_command *cmd);
    /** Extra numbers after a run; may be NULL. Returns how many it wrote (<= cap). */
    size_t (*extras)(const void *state, vds_drive_extra *out, size_t cap);
    /** Frees what init allocated; may be NULL. */
    void (*finish)(void *state);
} vds_driveline;

/** The registry: every driveline, in a fixed order (count may be NULL). */
const vds_driveline *const *vds_drivelines(size_t *count);
/** The driveline of that name, or NULL (also for a NULL name). */
const vds_driveline *vds_driveline_find(const char *name);
/** Index in the registry, or -1 (also for a NULL name). */
int vds_driveline_index(const char *name);

/* The registered drivelines (drivelines.c lists them). */
extern const vds_driveline vds_driveline_open, vds_driveline_locked, vds_driveline_lsd,
    vds_driveline_tcs, vds_driveline_ev_torque, vds_driveline_ev_slip, vds_driveline_vds_oracle,
    vds_driveline_vds;

#ifdef __cplusplus
}
#endif
#endif
