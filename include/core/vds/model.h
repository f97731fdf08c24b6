/**
 * @file model.h
 * @brief The driveline model of the paper, Eqs. (3)-(30), for n driven wheels.
 *
 * A driveline sets each wheel's angular speed omega_0 / u_i (Eq. 23); the
 * ground sets the vehicle speed V_x through the force balance, Eq. (26).
 * In the paper's notation, for wheel i with rolling radius in the driven mode
 * r_i^0 [m], longitudinal stiffness K_i [N] and ratio u_i [-]:
 *
 *   r_a^0   = sum(K_i r_i^0 / u_i) / sum(K_i)                  Eqs. (9), (24)
 *   m_Hi    = 1 - r_a^0 u_i / r_i^0                            Eqs. (6), (10), (11)
 *   s_i     = m_Hi + (1 - m_Hi) s_da                           Eq. (16)
 *   sum F_i(s_i) = F_sum                                       Eq. (26), solved for s_da
 *   V_a = omega_0 r_a^0, V_x = V_a (1 - s_da)                  Eqs. (5), (13)
 *   r_a*^0  = sum(K_i r_i^0) / (u_fd sum(K_i))                 Eq. (27)
 *   eta_vmp = V_x / V_a* = (1 - s_da) r_a^0 / r_a*^0           Eqs. (19), (29), (30)
 *   s_dv    = 1 - eta_vmp                                      Eq. (22)
 *
 * The paper's axle-equivalent wheel (n = 2, Fig. 1) and real wheels (n = 4,
 * 6, ...) are the same code: a wheel is whatever the caller lists.
 *
 * Real-time core: libm only, caller-owned fixed-size structs, no allocation,
 * no global state, bounded iterations.
 */
#ifndef VDS_MODEL_H
#define VDS_MODEL_H

#include <stddef.h>

#include "vds/status.h"
#include "vds/traction.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Largest number of driven wheels a vehicle may have. */
#define VDS_MAX_WHEELS 16

/* The model's domain, checked by vds_vehicle_check (closed ranges, SI units). Inside it every
 * number the model, the open differentials and the optimizer return is finite; the file
 * readers' ranges (docs/vehicle-file.md) lie inside it, and a terrain's variation (radius
 * factor up to 2) stays inside it too. */
#define VDS_R0_MIN_M 1e-3      /**< rolling radius r0 [m] */
#define VDS_R0_MAX_M 20.0
#define VDS_K_X_MIN_N 1.0      /**< longitudinal stiffness K_x [N per unit slip] */
#define VDS_K_X_MAX_N 1e10
#define VDS_MU_MIN 1e-4        /**< peak friction mu_px [-] */
#define VDS_MU_MAX 5.0
#define VDS_R_Z_MIN_N 1.0      /**< normal load R_z [N] */
#define VDS_R_Z_MAX_N 1e8
#define VDS_K_MIN 0.01         /**< traction-law coefficient k [-] */
#define VDS_K_MAX 1000.0
#define VDS_U_FD_MIN 0.01      /**< final drive ratio u_fd [-] */
#define VDS_U_FD_MAX 1000.0
#define VDS_OMEGA0_MIN 1e-8    /**< transfer-case speed omega_0 [rad/s] */
#define VDS_OMEGA0_MAX 1e8
#define VDS_F_SUM_MAX_N 1e9    /**< |F_sum| [N] */
#define VDS_U_REL_MIN 1e-6     /**< a ratio u_i relative to u_fd (vds_evaluate) [-] */
#define VDS_U_REL_MAX 1e6

/** One driven wheel (or axle-equivalent wheel). */
typedef struct {
    double r0_m;           /**< rolling radius in the driven mode r^0 [m], > 0 */
    double K_x_N;          /**< longitudinal stiffness K_x [N per unit slip], > 0 */
    vds_traction traction; /**< traction law, mu_px, R_z [N], k */
} vds_wheel;

/** What the model needs of a vehicle at one instant. */
typedef struct {
    size_t n;                          /**< number of driven wheels, 2 .. VDS_MAX_WHEELS */
    vds_wheel wheel[VDS_MAX_WHEELS];
    double u_fd;                       /**< final drive ratio u_fd [-] of the base driveline */
    double omega0_rad_s;               /**< transfer-case input speed omega_0 [rad/s], > 0 */
    double F_sum_N;                    /**< total circumferential force F_sum [N], Eq. (2) */
} vds_vehicle;

/** Stopping rules of the Eq. (26) solve. */
typedef struct {
    double tol_x;    /**< tolerance on x = V_x / V_a [-], relative for |x| > 1; default 1e-15 */
    int max_iter;    /**< iteration cap of the bracketed Newton; default 200 */
} vds_solve_opts;

/** Defaults of vds_solve_opts. */
vds_solve_opts vds_solve_opts_default(void);

/** Everything the model gives for one set of ratios. */
typedef struct {
    vds_status status;
    size_t n;
    double r_a0_m;       /**< generalized rolling radius r_a^0 [m], Eq. (24) */
    double r_a0_star_m;  /**< r_a*^0 [m], Eq. (27) */
    double s_da;         /**< generalized slippage of the vehicle [-], Eq. (26) */
    double V_a_m_s;      /**< theoretical velocity V_a [m/s], Eq. (5) */
    double V_a_star_m_s; /**< theoretical velocity of the base driveline V_a* [m/s], Eq. (21) */
    double V_x_m_s;      /**< actual velocity V_x [m/s], Eq. (13) */
    double eta_vmp;      /**< mobility index via Eq. (29) [-] */
    double eta_vmp_eq30; /**< the same via Eq. (30) [-] (a check) */
    double s_dv;         /**< generalized slippage for velocity losses [-], Eq. (22) */
    double residual_N;   /**< sum F_i - F_sum at the solution [N] */
    int iterations;      /**< evaluations of the force balance by the Eq. (26) solve's Halley
                              iteration (not the bracket's; its last step may take none:
                              docs/model.md); 0 in vds_optimize's result state */
    double u[VDS_MAX_WHEELS];            /**< ratios used [-] */
    double m_H[VDS_MAX_WHEELS];          /**< kinematic discrepancy factors [-], Eq. (11) */
    double s[VDS_MAX_WHEELS];            /**< tire slippages [-], Eq. (16) */
    double F_x_N[VDS_MAX_WHEELS];        /**< circumferential forces [N], Eq. (25) */
    double torque_N_m[VDS_MAX_WHEELS];   /**< wheel torques T = F_x r^0 [N m] */
    double omega_rad_s[VDS_MAX_WHEELS];  /**< wheel angular speeds omega_0 / u_i [rad/s], Eq. (23) */
    double V_t_m_s[VDS_MAX_WHEELS];      /**< theoretical wheel velocities [m/s], Eq. (3) */
    double power_W[VDS_MAX_WHEELS];      /**< wheel powers T omega [W] */
} vds_state;

/** Checks a vehicle: n in range and every parameter inside the model's domain (above):
 *  VDS_OK, VDS_ERR_WHEEL_COUNT or VDS_ERR_INVALID (NULL included). */
vds_status vds_vehicle_check(const vds_vehicle *veh);

/** Generalized rolling radius r_a^0 [m] for ratios u, Eqs. (9), (24). */
double vds_rolling_radius(const vds_vehicle *veh, const double *u);

/** r_a*^0 [m]: the generalized rolling radius with every ratio at u_fd, Eq. (27). */
double vds_rolling_radius_base(const vds_vehicle *veh);

/** Kinematic discrepancy factors m_H [-] for ratios u, Eqs. (6), (11). */
void vds_kinematic_discrepancy(const vds_vehicle *veh, const double *u, double *m_H);

/**
 * Solves Eq. (26) for the vehicle's actual speed and fills every field of out.
 *
 * The unknown is x = V_x / V_a = 1 - s_da: the force sum is strictly decreasing
 * in x, so a bracket [0, x_hi] and a safeguarded Newton step (bisection whenever a step
 * leaves the bracket or does not halve the step before last) converge always.
 * x = 0 (V_x = 0, every wheel at s = 1) bounds the forward motion: when F_sum is
 * at or above the force sum there the status is VDS_IMMOBILIZED and no speed
 * is reported (the fields other than status, n, u, r_a0_m, r_a0_star_m, m_H,
 * V_a, V_a*, V_t and omega are zero).
 *
 * @param[in]  veh   vehicle (checked)
 * @param[in]  u     n ratios u_i [-], each in [1e-6, 1e6] u_fd
 * @param[in]  opts  stopping rules; NULL for the defaults
 * @param[out] out   result: on VDS_OK every field and every entry at i < n written (entries
 *                   at i >= n keep what they held); on any other status zeros but for what
 *                   the status above names
 * @return out->status
 */
vds_status vds_evaluate(const vds_vehicle *veh, const double *u, const vds_solve_opts *opts,
                        vds_state *out);

/**
 * Fills out for ratios u when the vehicle speed V_x [m/s] is already known (for example from
 * the optimizer, which solves for the slippages and V_x together): Eqs. (3)-(30) without the
 * Eq. (26) solve. residual_N reports how far sum F_i is from F_sum. The status is VDS_OK.
 */
void vds_state_at_speed(const vds_vehicle *veh, const double *u, double V_x_m_s, vds_state *out);

/** 1 if every number of st that callers read (scalars, and the first n per-wheel values) is
 *  finite: no result with VDS_OK carries NaN or Inf. */
int vds_state_is_finite(const vds_state *st);

/** omega_0 [rad/s] that gives the base-driveline theoretical velocity V_a* [m/s] (Eqs. 21, 27). */
double vds_omega0_for_V_a_star(const vds_vehicle *veh, double V_a_star_m_s);

/** Parts of the resistance to motion, Eq. (2); signs as they act against motion. */
typedef struct {
    double rolling_resistance_coefficient; /**< f_r [-]: sum R_x = f_r sum R_z */
    double drawbar_pull_N;                 /**< F_d [N] */
    double acceleration_m_s2;              /**< a [m/s^2]: F_a = m a (negative when slowing) */
    double air_drag_N;                     /**< D_a [N] */
    double grade_deg;                      /**< theta_g [deg]: W sin(theta_g), negative downhill */
} vds_resistance;

/** F_sum [N] of Eq. (2) from its parts, for mass m [kg], gravity g [m/s^2] and sum R_z [N]. */
double vds_resistance_total(const vds_resistance *res, double mass_kg, double g_m_s2,
                            double sum_R_z_N);

#ifdef __cplusplus
}
#endif
#endif
