/**
 * @file simulate.h
 * @brief The paper's 1000 m study, made fair: open differentials, locked ratios, the equal-slip
 *        baseline and the VDS on the same stochastic terrain (Figs. 8-13, Tables 3-4, Eq. 31),
 *        and Monte Carlo over seeds.
 *
 * Stepping rule: quasi-static, along distance. The model has no state (every instant is an
 * equilibrium of Eq. 26), so the course is sampled at x_j = j dx and every driveline is
 * evaluated at the same x_j on the same terrain: the comparison is paired. (Stepping in time
 * with x advancing by V_x dt would make the drivelines sample different ground.) Means are over
 * the distance samples; V_time_mean = distance / time is reported beside them.
 *
 * Index: eta_vmp = V_x / V_a* with V_a* of the vehicle as designed (nominal rolling radii) at
 * the constant omega_0: the paper's constant 4.4705 m/s, so the eta and V_x gains agree.
 *
 * What is held equal: omega_0 (the paper's setting) for every driveline; for the budgeted ones
 * (equal-slip, vds) also the normalization's budget: power (the default: the reference
 * driveline's wheel power at each instant), mean wheel speed (sum 1/u = K) or the ratio sum
 * (sum u = U, the paper's Case III reading). The gains over open differentials and over locked
 * ratios each use the budget of the driveline compared with: under the power normalization the
 * VDS is run a second time with the locked driveline's power (VDS_DRIVELINE_VDS_LOCKED_POWER).
 *
 * Drivelines and motor limits: qs_driveline.h. Not part of the real-time core (allocates, uses
 * the terrain generator and OpenMP).
 */
#ifndef VDS_SIMULATE_H
#define VDS_SIMULATE_H

#include "vds/optimize.h"
#include "vds/qs_driveline.h"
#include "vds/terrain.h"

#ifdef __cplusplus
extern "C" {
#endif

enum {
    VDS_DRIVELINE_OPEN = 0,
    VDS_DRIVELINE_LOCKED = 1,
    VDS_DRIVELINE_EQUAL_SLIP = 2,
    VDS_DRIVELINE_VDS = 3,
    /** power normalization only: the VDS with the locked driveline's power (gain over locked) */
    VDS_DRIVELINE_VDS_LOCKED_POWER = 4,
    VDS_N_DRIVELINES = 5
};

/** "open", "locked", "equal-slip", "vds", "vds-locked-power". */
const char *vds_driveline_name(int d);
/** Parses a driveline name (the first four); VDS_OK or VDS_ERR_UNKNOWN_NAME. */
vds_status vds_driveline_parse(const char *name, size_t len, int *d);

/** Called with the number of steps (or runs) done so far; may be NULL. */
typedef void (*vds_progress_fn)(size_t done, size_t total, void *ctx);

typedef struct {
    double distance_m;      /**< course length; default 1000 */
    double dx_m;            /**< step; default 0.02 */
    unsigned long seed;     /**< terrain seed; default 1 */
    unsigned drivelines;    /**< bit d: driveline d; default open, locked, equal-slip, vds */
    vds_normalization norm; /**< budget of equal-slip and vds; default power */
    double norm_target;     /**< U or K; NAN for the default n u_fd or n / u_fd */
    int no_skid;            /**< default 1 */
    int keep_series;        /**< 1: keep the per-step series in the result */
    vds_progress_fn progress; /**< per-step progress of one course (about every 1 %); NULL */
    void *progress_ctx;
} vds_sim_config;

vds_sim_config vds_sim_config_default(void);

#define VDS_SIM_MAX_AXLES VDS_MAX_AXLES

/** Statistics of one driveline over the course. */
typedef struct {
    size_t steps, mobile;
    double immobilized_fraction;       /**< steps traction cannot carry / steps */
    double motor_limited_fraction;     /**< steps the motors cannot deliver / steps */
    double infeasible_fraction;        /**< steps without a solution for the budget / steps */
    double limit_active_fraction;      /**< mobile steps where a motor limit decided / steps */
    double eta_mean, eta_std, eta_min, eta_max; /**< over mobile steps */
    double V_mean, V_std, V_min, V_max;         /**< [m/s], over mobile steps */
    double V_time_mean;                /**< distance / time over the mobile steps [m/s] */
    double power_mean_W;               /**< mean of sum T_i omega_i [W] */
    double slip_power_loss_mean_W;     /**< mean of sum F_i (V_t,i - V_x) [W] */
    double tractive_efficiency_mean;   /**< mean of F_sum V_x / sum T_i omega_i [-] */
    double braking_fraction;           /**< mobile steps with a wheel braking (F_i < 0) / steps */
    double dF_LR_max_N[VDS_SIM_MAX_AXLES]; /**< max |F_left - F_right| per axle [N] (0: no pair) */
    double dF_LR_max_all_N;            /**< the largest over the axles [N] */
    double alpha_max_deg;              /**< Eq. (31) as printed, from dF_LR_max_all; NAN without
                                            geometry */
    double yaw_moment_max_N_m;         /**< max over steps of |sum over axles 0.5 B (F_R - F_L)| */
    double alpha_yaw_deg;              /**< the same yaw moment reacted over the wheelbase by two
                                            tyres: M / (2 C_alpha l_2) (docs/model.md); NAN
                                            without geometry */
} vds_sim_stats;

/** A paired comparison: a driveline against a base, over the steps where both move. */
typedef struct {
    size_t steps;
    double eta_base, eta;          /**< the two means of eta */
    double gain_percent;           /**< 100 (eta / eta_base - 1) */
    double gain_V_percent;         /**< the same for V_x */
} vds_sim_gain;

typedef struct {
    vds_sim_config config;
    size_t n_wheels, n_points;
    int n_axles;
    vds_sim_stats stats[VDS_N_DRIVELINES];
    vds_sim_gain over_open;        /**< vds against open differentials (open's budget) */
    vds_sim_gain over_locked;      /**< vds against locked ratios (locked's budget) */
    vds_sim_gain over_equal_slip;  /**< vds against equal slip (the same budget) */
    /* the same as over_open, under the names of version 0.1 (until every writer moves) */
    size_t paired_steps;
    double gain_percent, gain_V_percent, eta_open_paired, eta_vds_paired;
    /* per-step series when keep_series: [d][j] and [d][wheel * n_points + j] */
    unsigned char *status[VDS_N_DRIVELINES]; /**< 0 ok, else the step's vds_status (> 0), 9 error */
    double *eta[VDS_N_DRIVELINES], *V[VDS_N_DRIVELINES], *s_da[VDS_N_DRIVELINES];
    double *u[VDS_N_DRIVELINES], *s[VDS_N_DRIVELINES], *F[VDS_N_DRIVELINES];
    double *T[VDS_N_DRIVELINES], *omega[VDS_N_DRIVELINES];
    vds_terrain terrain;      /**< kept with the series */
} vds_sim_result;

/**
 * Runs one course.
 * @return VDS_OK; VDS_ERR_CONFIG (distance, step, drivelines, normalization); VDS_ERR_INVALID
 *         (NULL, or an invalid vehicle); VDS_ERR_NOMEM.
 */
vds_status vds_simulate(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                        const vds_sim_config *cfg, vds_sim_result *res);
void vds_sim_result_free(vds_sim_result *res);

/** Mean, standard deviation and the 95 % t-interval of the mean of a per-run quantity. */
typedef struct {
    size_t n;                       /**< runs where it is defined */
    double mean, std, ci95_lo, ci95_hi;
} vds_mc_interval;

/** Monte Carlo over seeds cfg->seed .. cfg->seed + runs - 1. */
typedef struct {
    size_t runs;
    vds_mc_interval gain_over_open, gain_over_locked, gain_over_equal_slip; /**< [%] */
    double eta_mean[VDS_N_DRIVELINES];     /**< mean over runs of each run's eta_mean */
    double immobilized_fraction[VDS_N_DRIVELINES];
    double motor_limited_fraction[VDS_N_DRIVELINES];
    /* gain_over_open under the names of version 0.1 */
    double gain_mean, gain_std, gain_ci95_lo, gain_ci95_hi;
} vds_mc_summary;

/**
 * Runs the courses in parallel (OpenMP, `threads` threads; 0 = the OpenMP default). Each run's
 * results go to per_run[k] (runs entries, may be NULL; without series); the summary is
 * aggregated in seed order, so it is identical for any thread count. progress (may be NULL)
 * counts runs. Returns VDS_OK, or the first failing run's status.
 */
vds_status vds_monte_carlo(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                           const vds_sim_config *cfg, size_t runs, int threads,
                           vds_sim_result *per_run, vds_mc_summary *out, vds_progress_fn progress,
                           void *progress_ctx);

#ifdef __cplusplus
}
#endif
#endif
