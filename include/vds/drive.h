/**
 * @file drive.h
 * @brief `vds drive`: the time-domain vehicle on a course, every driveline on the same terrain
 *        realization, its metrics, the steady state on uniform soil and Monte Carlo over seeds.
 *
 * The pieces: the plant (drive_plant.h: body, wheel spin, loads; drive_tyre.h: Eq. 25 under
 * combined slip with relaxation), the motors (drive_motor.h), the differentials
 * (drive_differential.h), the terrain along each wheel's track (drive_track.h), the course and
 * its path following (drive_course.h, drive_steering.h), the mission (drive_driver.h) and the
 * drivelines behind one per-step interface (drive_driveline.h). docs/dynamics.md gives the
 * equations, the choices and the parameters.
 *
 * A run: every selected driveline starts from the same state (the locked driveline's
 * quasi-static equilibrium on the nominal soil at the mode's operating point) at the start of
 * the course and drives until its rear reference point has covered the distance, it has been
 * stuck for stuck_abort_s, or the time limit. The terrain of a run depends on the seed only, so
 * the comparison is paired.
 *
 * Metrics (JSON keys under drivelines.NAME; docs/dynamics.md "Metrics"):
 *   V_mean_m_s            distance / time (the reference point's progress along the course)
 *   eta_mean              V_mean / V_a* with the vehicle's V_a* (omega_0 r_a*^0, Eq. 21)
 *   energy_Wh_per_km      net motor energy per distance
 *   slip_power_loss_mean_W, lateral_power_loss_mean_W   time means of sum F_x (V_t - v_l) and
 *                         of -sum F_y v_c (the tyres' sliding losses)
 *   circulating_power_mean_W  time mean of sum max(0, -T_i omega_i) while sum T_i omega_i > 0:
 *                         power flowing back into the driveline through braking wheels
 *   stuck_events          episodes with |V| < 0.1 m/s for more than 2 s
 *   time_s, path_rms_m    time taken; RMS offset of the reference point from the path
 *   energy_balance_error  (E_motor - dKE - W_res - W_slip - W_lat - W_brake - W_diff) / E_motor
 *   V_steady_m_s          steady speed on uniform soil (the terrain's means): on the same circle,
 *                         else on a straight
 *
 * Not part of the real-time core (allocates, uses GSL and OpenMP).
 */
#ifndef VDS_DRIVE_H
#define VDS_DRIVE_H

#include "vds/drive_course.h"
#include "vds/drive_driveline.h"
#include "vds/drive_steering.h"
#include "vds/terrain.h"

#ifdef __cplusplus
extern "C" {
#endif

#define VDS_DRIVE_MAX_DRIVELINES 16

/** Progress of one run: the fraction of its distance covered and the simulated time [s]
 *  (called every 1000 steps). */
typedef void (*vds_drive_run_progress_fn)(double fraction, double t_s, void *ctx);

typedef struct {
    vds_drive_mode mode;       /**< default fixed-omega0 */
    double speed_m_s;          /**< speed mode: target (> 0) */
    double power_W;            /**< power mode: budget (> 0) */
    double distance_m;         /**< along the course; default 1000 */
    double dt_s;               /**< plant step; default 0.001 */
    double terrain_dx_m;       /**< terrain grid along the tracks; default 0.02 */
    unsigned long seed;        /**< terrain seed; default 1 */
    unsigned drivelines;       /**< bit k: registry entry k (vds_drivelines); default all */
    vds_drive_params params;
    vds_steering steering;
    int steady;                /**< 1: also V_steady on uniform soil; default 1 */
    double steady_max_s;       /**< longest steady-state run; default 200 */
    double stuck_abort_s;      /**< end a run stuck this long; default 20 */
    double time_limit_s;       /**< 0: max(120 s, 20 distance / V_start) */
    double series_every_s;     /**< time series sampling when keep_series; default 0.01 */
    int keep_series;
    vds_drive_run_progress_fn progress; /**< single runs only (not Monte Carlo); may be NULL */
    void *progress_ctx;
} vds_drive_config;

vds_drive_config vds_drive_config_default(void);

/** The steady state on uniform soil (vds_drive_steady). */
typedef struct {
    int converged;             /**< the speed changed by < 1e-6 of itself over the last second */
    double t_s;                /**< time it took */
    double V_m_s;              /**< speed of the centre of mass */
    double yaw_rate_rad_s;
    double motor_power_W;
    double circulating_power_W;
    double s[VDS_MAX_WHEELS];          /**< slip states (the paper's slippage at steady state) */
    double F_x_N[VDS_MAX_WHEELS];      /**< along each wheel */
    double F_y_N[VDS_MAX_WHEELS];      /**< across each wheel */
    double R_z_N[VDS_MAX_WHEELS];      /**< loads (with transfer) */
    double T_N_m[VDS_MAX_WHEELS];      /**< wheel torques */
    double omega_rad_s[VDS_MAX_WHEELS];
} vds_drive_steady_state;

/** One driveline's run. */
typedef struct {
    vds_status status;         /**< VDS_OK, or the error that stopped it */
    int completed;             /**< covered the distance */
    int ended_stuck;           /**< ended after stuck_abort_s at rest */
    long steps;
    double distance_m, time_s;
    double V_mean_m_s, eta_mean;
    double energy_Wh_per_km;
    double motor_energy_J, motor_power_mean_W;
    double slip_power_loss_mean_W, lateral_power_loss_mean_W, circulating_power_mean_W;
    double brake_power_loss_mean_W, differential_power_loss_mean_W, resistance_power_mean_W;
    double kinetic_energy_change_J;
    double energy_balance_error;
    size_t stuck_events;
    double path_rms_m, path_max_m;
    double V_steady_m_s;       /**< NAN unless computed and converged */
    int steady_converged;
    vds_drive_steady_state steady; /**< when computed (cfg->steady) */
    unsigned differential_unresolved; /**< steps whose differential states did not settle */
    unsigned terrain_beyond_grid;     /**< terrain samples beyond the grid (should be 0) */
    size_t n_extras;
    vds_drive_extra extra[VDS_DRIVE_MAX_EXTRAS];
} vds_drive_metrics;

/** A time series: n_rows rows of vds_drive_series_columns(n_wheels) values. */
typedef struct {
    size_t n_rows, n_cols, cap_rows;
    double *data;
} vds_drive_series;

typedef struct {
    vds_drive_config config;
    size_t n_drivelines;       /**< entries of the registry */
    double V_a_star_m_s;
    vds_drive_metrics metrics[VDS_DRIVE_MAX_DRIVELINES];   /**< by registry index */
    vds_drive_series series[VDS_DRIVE_MAX_DRIVELINES];     /**< when keep_series */
} vds_drive_result;

/**
 * The vehicle as vds drive needs it: geometry (tread, wheelbase, cornering stiffness, two or
 * more axles) and dynamics (h_cg, I_z, J, sigma_x, sigma_y, motor time constant) given, and
 * F_sum >= 0. A missing dynamics field is an error naming it, unless reference_dynamics is 1:
 * then the reference values of docs/dynamics.md fill the missing ones (I_z = m (l^2 + B^2) / 12).
 * @return VDS_OK or VDS_ERR_CONFIG (message in err).
 */
vds_status vds_drive_prepare_vehicle(const vds_vehicle_spec *in, int reference_dynamics,
                                     vds_vehicle_spec *out, char *err);

/**
 * What the configuration's mode holds equal, in one line for every output, e.g. "fixed-omega0:
 * transfer-case speed omega_0 = 38.27 rad/s held for every driveline, resistance F_sum =
 * 13828 N (the paper's setting); compare speed".
 */
void vds_drive_mode_describe(const vds_drive_config *cfg, const vds_vehicle_spec *veh, char *buf,
                             size_t cap);

/**
 * Checks the vehicle's sensors section against what the vds driveline's estimator can take at
 * cfg's dt (the ground speed's latency at most VDS_EST_MAX_DELAY - 1 estimator samples).
 * VDS_OK (also when cfg does not select vds) or VDS_ERR_INPUT, the message naming the field.
 */
vds_status vds_drive_check_sensors(const vds_vehicle_spec *veh, const vds_drive_config *cfg,
                                   char *err);

/** Checks a configuration: VDS_OK or VDS_ERR_CONFIG (message in err). */
vds_status vds_drive_check_config(const vds_drive_config *cfg, char *err);

/**
 * Runs every selected driveline on the terrain of cfg->seed (and, with cfg->steady, on uniform
 * soil). veh must have passed vds_drive_prepare_vehicle.
 * @return VDS_OK; VDS_IMMOBILIZED if the vehicle cannot move on the nominal soil; an error.
 */
vds_status vds_drive_run(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                         const vds_course *course, const vds_drive_config *cfg,
                         vds_drive_result *res, char *err);
void vds_drive_result_free(vds_drive_result *res);

/**
 * One driveline (registry index k) on the terrain of `seed`; series may be NULL.
 */
vds_status vds_drive_run_one(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                             const vds_course *course, const vds_drive_config *cfg, size_t k,
                             unsigned long seed, vds_drive_metrics *m, vds_drive_series *series,
                             char *err);

/**
 * Steady state of driveline k on uniform soil (every process at its mean): runs until the speed
 * changes by less than 1e-6 of itself over a second (converged = 1) or cfg->steady_max_s, on a
 * straight or a circle of the course's radius long enough for it (for a course file: a straight,
 * as a varying course has no steady state).
 */
vds_status vds_drive_steady(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                            const vds_course *course, const vds_drive_config *cfg, size_t k,
                            vds_drive_steady_state *out, char *err);

/** vds_drive_steady into m->steady, m->V_steady_m_s (NAN unless converged), m->steady_converged. */
vds_status vds_drive_steady_metrics(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                                    const vds_course *course, const vds_drive_config *cfg,
                                    size_t k, vds_drive_metrics *m, char *err);

/** Number of columns of a time series for n wheels; name of column j ("" past the end). */
size_t vds_drive_series_columns(size_t n_wheels);
void vds_drive_series_column_name(const vds_vehicle_spec *veh, size_t j, char *buf, size_t cap);
void vds_drive_series_free(vds_drive_series *s);

/** A mean with its t-interval (GSL's t quantile, as vds simulate). */
typedef struct {
    size_t n;
    double mean, std, ci95_lo, ci95_hi;
} vds_drive_stat;

typedef struct {
    vds_drive_stat V_mean_m_s, eta_mean, energy_Wh_per_km, slip_power_loss_mean_W,
        circulating_power_mean_W, stuck_events, path_rms_m;
    vds_drive_stat V_gain_percent;      /**< paired: 100 (V / V_ref - 1) per run */
    vds_drive_stat energy_change_percent; /**< paired: 100 (E/km / E/km_ref - 1) per run */
    double completed_fraction;
    double energy_balance_error_max;    /**< largest |error| over the runs */
} vds_drive_mc_stats;

typedef struct {
    size_t runs;
    int reference;                      /**< registry index the paired numbers refer to */
    vds_drive_mc_stats dl[VDS_DRIVE_MAX_DRIVELINES];
} vds_drive_mc_summary;

/** Called after each finished (seed, driveline) task with the number done (one thread at a time). */
typedef void (*vds_drive_progress_fn)(size_t done, size_t total, void *ctx);

/**
 * Monte Carlo over seeds cfg->seed .. cfg->seed + runs - 1: every (seed, driveline) pair is a
 * task (OpenMP, `threads` threads, 0 = the OpenMP default); per_run[run * n_registry + k] gets the
 * metrics (may be NULL); the summary is aggregated in seed order, so it does not depend on the
 * thread count. The paired reference is `locked` when selected, else the first selected.
 */
vds_status vds_drive_monte_carlo(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                                 const vds_course *course, const vds_drive_config *cfg,
                                 size_t runs, int threads, vds_drive_metrics *per_run,
                                 vds_drive_mc_summary *out, vds_drive_progress_fn progress,
                                 void *progress_ctx, char *err);

#ifdef __cplusplus
}
#endif
#endif
