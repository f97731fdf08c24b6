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
 *   energy_balance_error  (E_motor - dKE - W_res - W_slip - W_lat - W_brake - W_diff) / E_ref,
 *                         E_ref = max(E_motor, |dKE| + |W_res| + ... + |W_diff|) (0 when both are 0)
 *   V_steady_m_s          steady speed on uniform soil (the terrain's means): on the same circle,
 *                         else on a straight
 *
 * Diverged runs (docs/dynamics.md, "Diverged runs"). Every step is watched: a state that is not
 * finite, a wheel whose load would be negative (it lifts off: the vehicle tips), a speed far
 * beyond what the motors can give, more kinetic energy than the start's plus all the motors
 * gave, or an energy balance that does not close (|residual| > VDS_DRIVE_BALANCE_MAX (E_ref +
 * the start's kinetic energy)); at the end every metric must be finite and the balance close. A
 * failing run stops there and returns VDS_ERR_NO_CONVERGENCE with a message saying what, when,
 * the vehicle's values that look wrong and what to change; a run that returns VDS_OK has finite
 * metrics (energy_Wh_per_km is NAN only when it covered 1 m or less) and a closing balance.
 *
 * Pointers: every function returns VDS_ERR_INVALID for a NULL input or output (vds_drive_run_one:
 * series may be NULL); err (VDS_ERRMSG_LEN bytes) may be NULL, then no message is written. The
 * free functions accept NULL. Inputs are checked at each entry (vehicle, terrain, course and
 * configuration, with messages naming the field), so a zeroed or hand-filled struct gives an
 * error, never a crash.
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
/** The plant step's range [s]. */
#define VDS_DRIVE_DT_MIN_S 1e-5
#define VDS_DRIVE_DT_MAX_S 0.01
/** The energy balance's bound: |residual| <= VDS_DRIVE_BALANCE_MAX (E_ref + the start's kinetic
 *  energy) (docs/dynamics.md, "Diverged runs"). Normal runs close to 1e-6 of E_motor. */
#define VDS_DRIVE_BALANCE_MAX 0.01
/** Values a time series may hold per driveline: 2^25 doubles, 256 MiB (a 1000 m run of a 4x4
 *  sampled every 1 ms takes 1.6e7). */
#define VDS_DRIVE_SERIES_MAX_VALUES ((size_t)1 << 25)
/** Most threads vds_drive_monte_carlo takes. */
#define VDS_DRIVE_MAX_THREADS 1024

/** Progress of one run: the fraction of its distance covered and the simulated time [s]
 *  (called every 1000 steps). */
typedef void (*vds_drive_run_progress_fn)(double fraction, double t_s, void *ctx);

typedef struct {
    vds_drive_mode mode;       /**< default fixed-omega0 */
    double speed_m_s;          /**< speed mode: target (> 0) */
    double power_W;            /**< power mode: budget (> 0) */
    double distance_m;         /**< along the course, 0 < d <= VDS_COURSE_MAX_M; default 1000 */
    double dt_s;               /**< plant step, VDS_DRIVE_DT_MIN_S to _MAX_S; default 0.001 */
    double terrain_dx_m;       /**< terrain grid along the tracks, 1e-3 <= dx <= 1 m (at most 1e8
                                    points per wheel); default 0.02 */
    unsigned long seed;        /**< terrain seed; default 1 */
    unsigned drivelines;       /**< bit k: registry entry k (vds_drivelines); default all */
    vds_drive_params params;
    vds_steering steering;
    int steady;                /**< 1: also V_steady on uniform soil; default 1 */
    double steady_max_s;       /**< longest steady-state run, 1 < t <= 1e5 s; default 200 */
    double stuck_abort_s;      /**< end a run stuck this long, 2 < t <= 1e6 s; default 20 */
    double time_limit_s;       /**< 0 <= t <= 1e7 s; 0: max(120 s, 20 distance / V_start) */
    double series_every_s;     /**< time series sampling when keep_series, dt <= every <= 10 s,
                                    rounded to whole steps (docs/dynamics.md, "Rates");
                                    default 0.01 */
    int keep_series;
    size_t series_max_values;  /**< the series' cap, 1 to VDS_DRIVE_SERIES_MAX_VALUES values;
                                    0 (default): VDS_DRIVE_SERIES_MAX_VALUES */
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

/** A time series: n_rows rows of vds_drive_series_columns(n_wheels) values, at most
 *  VDS_DRIVE_SERIES_MAX_VALUES values in all. */
typedef struct {
    size_t n_rows, n_cols, cap_rows;
    double every_s;            /**< the interval the rows have: series_every_s rounded to whole
                                    steps of dt (at least one) */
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
 * The vehicle as vds drive needs it: inside the model's domain (model.h: 2 to VDS_MAX_WHEELS
 * wheels, each field named when out of range) and vds_vehicle_spec_check, geometry (tread,
 * wheelbase, cornering stiffness, two or more axles) and dynamics (h_cg, I_z, J, sigma_x,
 * sigma_y, motor time constant) given, and F_sum >= 0. A missing dynamics field (0) is an error
 * naming it, unless reference_dynamics is 1: then the reference values of docs/dynamics.md fill
 * the missing ones (I_z = m (l^2 + B^2) / 12). No physical bound is put on the dynamics beyond
 * the reader's ranges: values that make a run diverge are reported by the run, with the value
 * that looks wrong (docs/dynamics.md, "Diverged runs").
 * @return VDS_OK; VDS_ERR_CONFIG or VDS_ERR_WHEEL_COUNT (message in err); VDS_ERR_INVALID for a
 *         NULL in or out.
 */
vds_status vds_drive_prepare_vehicle(const vds_vehicle_spec *in, int reference_dynamics,
                                     vds_vehicle_spec *out, char *err);

/**
 * What the configuration's mode holds equal, in one line for every output, e.g. "fixed-omega0:
 * transfer-case speed omega_0 = 38.27 rad/s held for every driveline, resistance F_sum =
 * 13828 N (the paper's setting); compare speed". A NULL buf (or cap 0) is a no-op; a NULL cfg
 * or veh gives "".
 */
void vds_drive_mode_describe(const vds_drive_config *cfg, const vds_vehicle_spec *veh, char *buf,
                             size_t cap);

/**
 * Checks the vehicle's sensors section against what the vds driveline's estimator can take at
 * cfg's dt (the ground speed's latency at most VDS_EST_MAX_DELAY - 1 estimator samples).
 * VDS_OK (also when cfg does not select vds) or VDS_ERR_INPUT, the message naming the field;
 * VDS_ERR_INVALID for a NULL veh or cfg or an invalid sensors section (vds_vehicle_spec_check).
 */
vds_status vds_drive_check_sensors(const vds_vehicle_spec *veh, const vds_drive_config *cfg,
                                   char *err);

/**
 * Checks a configuration: every field in the range its comment gives (mode one of the three,
 * drivelines a non-empty subset of the registry, every number finite). VDS_OK, VDS_ERR_CONFIG
 * (the message names the field, its value and what is allowed) or VDS_ERR_INVALID (NULL cfg).
 */
vds_status vds_drive_check_config(const vds_drive_config *cfg, char *err);

/**
 * Runs every selected driveline on the terrain of cfg->seed (and, with cfg->steady, on uniform
 * soil), stopping at the first that fails. veh must pass vds_drive_prepare_vehicle's checks
 * (they are repeated: a vehicle without dynamics is VDS_ERR_CONFIG), ter those of
 * vds_track_check_spec, course must come from vds_course_make or vds_course_parse and reach
 * cfg->distance_m.
 * @return VDS_OK; VDS_IMMOBILIZED (or another physical status of vds_evaluate) if the vehicle
 *         cannot move on the nominal soil; VDS_MOTOR_LIMITED if the mode's start turns the
 *         wheels at or above a motor's speed limit; VDS_ERR_NO_CONVERGENCE for a diverged run
 *         (above); VDS_ERR_CONFIG, VDS_ERR_INVALID, VDS_ERR_NOMEM. The failing driveline's
 *         metrics hold its status.
 */
vds_status vds_drive_run(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                         const vds_course *course, const vds_drive_config *cfg,
                         vds_drive_result *res, char *err);
/** Frees the series of a result (NULL: nothing). */
void vds_drive_result_free(vds_drive_result *res);

/**
 * One driveline (registry index k) on the terrain of `seed`; series may be NULL (else it is
 * filled every cfg->series_every_s, rounded to whole steps, and freed with
 * vds_drive_series_free even on failure). Statuses as vds_drive_run; a series that would pass
 * its cap (cfg->series_max_values, else VDS_DRIVE_SERIES_MAX_VALUES) is VDS_ERR_CONFIG, checked
 * at the start for the distance at the start speed and again while it grows. m->status is the
 * returned status.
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

/** vds_drive_steady into m->steady, m->V_steady_m_s (NAN unless converged), m->steady_converged;
 *  a failure also sets m->status. The steady run is watched as a run is (VDS_ERR_NO_CONVERGENCE). */
vds_status vds_drive_steady_metrics(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                                    const vds_course *course, const vds_drive_config *cfg,
                                    size_t k, vds_drive_metrics *m, char *err);

/** Number of columns of a time series for n wheels (n above VDS_MAX_WHEELS counts as
 *  VDS_MAX_WHEELS); name of column j ("" past the end, or for a wheel column when veh is NULL;
 *  a NULL buf or cap 0: nothing written). */
size_t vds_drive_series_columns(size_t n_wheels);
void vds_drive_series_column_name(const vds_vehicle_spec *veh, size_t j, char *buf, size_t cap);
/** Frees a series' rows and zeroes it (NULL: nothing). */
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
 * runs 1 to 100000, threads 0 to VDS_DRIVE_MAX_THREADS (more threads than tasks are not
 * started), else VDS_ERR_CONFIG; NULL veh, ter, course, cfg or out: VDS_ERR_INVALID. A failing
 * task fails the whole: the status and message of the first failing (run, driveline) in seed
 * order (the same whatever the thread count), e.g. VDS_ERR_NO_CONVERGENCE for a diverged run.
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
