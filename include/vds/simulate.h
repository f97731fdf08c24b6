/**
 * @file simulate.h
 * @brief The paper's 1000 m study: open differentials, locked ratios and the VDS on the same
 *        stochastic terrain (Figs. 8-13, Tables 3-4, Eq. 31), and Monte Carlo over seeds.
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
 * Drivelines:
 *   open    three open differentials of unity ratio (vds_open_differential): equal torques;
 *           an instant where the weakest wheel cannot carry its share is immobilized.
 *   locked  every wheel at u_fd, kinematically rigid (Eq. 26 with u_i = u_fd).
 *   vds     vds_optimize at every instant, warm-started along the course. For the power
 *           normalization the reference is the open driveline's wheel power at that instant
 *           (the locked driveline's where the open one is immobilized).
 *
 * Not part of the real-time core (allocates, uses the terrain generator).
 */
#ifndef VDS_SIMULATE_H
#define VDS_SIMULATE_H

#include "vds/optimize.h"
#include "vds/terrain.h"

#ifdef __cplusplus
extern "C" {
#endif

enum { VDS_DRIVELINE_OPEN = 0, VDS_DRIVELINE_LOCKED = 1, VDS_DRIVELINE_VDS = 2, VDS_N_DRIVELINES = 3 };

/** "open", "locked", "vds". */
const char *vds_driveline_name(int d);

typedef struct {
    double distance_m;      /**< course length; default 1000 */
    double dx_m;            /**< step; default 0.02 */
    unsigned long seed;     /**< terrain seed; default 1 */
    unsigned drivelines;    /**< bit d: driveline d; default all three */
    vds_normalization norm; /**< VDS normalization; default ratio-sum */
    double norm_target;     /**< U or K; NAN for the default; power uses the open driveline */
    int no_skid;            /**< default 1 */
    int keep_series;        /**< 1: keep the per-step series in the result */
} vds_sim_config;

vds_sim_config vds_sim_config_default(void);

#define VDS_SIM_MAX_AXLES 8

/** Statistics of one driveline over the course. */
typedef struct {
    size_t steps, mobile;
    double immobilized_fraction;       /**< steps not mobile / steps */
    double eta_mean, eta_std, eta_min, eta_max; /**< over mobile steps */
    double V_mean, V_std, V_min, V_max;         /**< [m/s], over mobile steps */
    double V_time_mean;                /**< distance / time over the mobile steps [m/s] */
    double slip_power_loss_mean_W;     /**< mean of sum F_i (V_t,i - V_x) [W] */
    double tractive_efficiency_mean;   /**< mean of F_sum V_x / sum T_i omega_i [-] */
    double dF_LR_max_N[VDS_SIM_MAX_AXLES]; /**< max |F_left - F_right| per axle [N] (0: no pair) */
    double dF_LR_max_all_N;            /**< the largest over the axles [N] */
    double alpha_max_deg;              /**< Eq. (31) from dF_LR_max_all; NAN without geometry */
} vds_sim_stats;

typedef struct {
    vds_sim_config config;
    size_t n_wheels, n_points;
    int n_axles;
    vds_sim_stats stats[VDS_N_DRIVELINES];
    size_t paired_steps;      /**< steps where open and vds are both mobile */
    double gain_percent;      /**< 100 (mean eta_vds / mean eta_open - 1) over paired steps */
    double gain_V_percent;    /**< the same for V_x */
    double eta_open_paired, eta_vds_paired; /**< the two means behind gain_percent */
    /* per-step series when keep_series: [d][j] and [d][wheel * n_points + j] */
    unsigned char *status[VDS_N_DRIVELINES];
    double *eta[VDS_N_DRIVELINES], *V[VDS_N_DRIVELINES], *s_da[VDS_N_DRIVELINES];
    double *u[VDS_N_DRIVELINES], *s[VDS_N_DRIVELINES], *F[VDS_N_DRIVELINES];
    double *T[VDS_N_DRIVELINES], *omega[VDS_N_DRIVELINES];
    vds_terrain terrain;      /**< kept with the series */
} vds_sim_result;

/** Runs one course. Returns 0, or -1 on invalid configuration or allocation failure. */
int vds_simulate(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                 const vds_sim_config *cfg, vds_sim_result *res);
void vds_sim_result_free(vds_sim_result *res);

/** Monte Carlo over seeds cfg->seed .. cfg->seed + runs - 1. */
typedef struct {
    size_t runs;
    double gain_mean, gain_std, gain_ci95_lo, gain_ci95_hi; /**< of gain_percent, t-interval */
    double eta_mean[VDS_N_DRIVELINES];     /**< mean over runs of each run's eta_mean */
    double immobilized_fraction[VDS_N_DRIVELINES];
} vds_mc_summary;

/** Called after each finished run with the number done so far (one thread at a time). */
typedef void (*vds_progress_fn)(size_t done, size_t total, void *ctx);

/**
 * Runs the courses in parallel (OpenMP, `threads` threads; 0 = the OpenMP default). Each run's
 * stats go to per_run[k] (runs entries, may be NULL); the summary is aggregated in seed order,
 * so it is identical for any thread count. progress may be NULL. Returns 0, or -1 if a run failed.
 */
int vds_monte_carlo(const vds_vehicle_spec *veh, const vds_terrain_spec *ter,
                    const vds_sim_config *cfg, size_t runs, int threads, vds_sim_result *per_run,
                    vds_mc_summary *out, vds_progress_fn progress, void *progress_ctx);

#ifdef __cplusplus
}
#endif
#endif
