/**
 * @file estimator.h
 * @brief What a vehicle computer can know of the soil: the VDS's inputs estimated from sensors.
 *
 * vds_controller needs, per wheel, the peak friction mu_px, the law coefficient k, the rolling
 * radius r0 and the normal load R_z, and the resistance F_sum: none is measured. This module
 * estimates them from what a vehicle has (docs/estimation.md):
 *
 *   wheel encoders     cumulative counts per wheel (counts_per_rev per revolution)
 *   motor torque       from the motor current, per wheel [N m]
 *   IMU                a_x, a_y [m/s^2] (with a bias), yaw rate [rad/s]
 *   ground speed       GNSS or radar [m/s], at a lower rate and with a latency
 *
 * Estimators (every sample, period dt):
 *   1. Wheel observer (an unknown-input observer as a Kalman filter), per wheel, state
 *      (theta, omega, F): theta' = omega, J omega' = T - r F - M_rr, F a random walk; the
 *      encoder angle is measured (quantization noise (2 pi / cpr)^2 / 12). It gives the wheel
 *      speed omega_i and the circumferential force F_i = (T_i - J omega_i') / r_i.
 *   2. Vehicle speed, a Kalman filter on (V, b_ax): V' = a_x - b_ax, the bias a random walk;
 *      measurements: the ground speed (compared with the estimate of `latency` samples ago,
 *      the correction applied now), and a free-rolling wheel's speed omega r0 when its torque
 *      is small (with every wheel driven no wheel rolls free, so this is the exception).
 *   3. Normal loads from the IMU: static loads plus longitudinal transfer m a_x h_cg shared
 *      over the axles as a rigid beam (by each axle's distance from the mean axle position),
 *      plus lateral transfer m a_y h_cg / B, shared by the axles as their static loads.
 *   4. Resistance from the force balance: F_sum = sum F_i - m a_x (Eq. 2 with the
 *      acceleration force moved to the left), low-passed with f_sum_tau_s (0.3 s).
 *   5. Traction parameters per wheel, every traction_every samples on the means of the
 *      samples since the last step (a boxcar), each wheel at its own path speed
 *      v_i = V_x - side r B / 2 (r the IMU's yaw rate: in a turn the outer wheels travel
 *      faster), in two decoupled steps (the slip-slope method):
 *      a. the rolling radius r0 and the slip stiffness C = mu k R_z from the lower part of the
 *         law (samples with F / (mu R_z) below linear_y_max): v_i / omega = r0 (1 - s) with
 *         s = g / C, g = -mu R_z ln(1 - F / (mu R_z)) (F itself at small forces; mu the
 *         estimate when identifiable, else the larger of it and the prior), linear in
 *         (r0, r0 / C): least squares with forgetting in information form, the prior kept at
 *         full weight (Lambda <- lambda Lambda + (1 - lambda) Lambda_0 + H^T H / R), so a
 *         wheel that works at one slip fixes only r0 - (r0 / C) g and the prior the rest;
 *      b. the peak friction mu from every sample, with k = C / (mu R_z) tied to the slope:
 *         y = F / R_z = mu (1 - e^{-C s / (mu R_z)}), s = 1 - v_i / (omega r0), a scalar
 *         recursive Gauss-Newton step with forgetting; mu kept at or above the largest
 *         normalized force seen lately (less 2 sigma_y) and at or above C / (5 k_prior R_z), the
 *         slope C within a factor 5 of the prior's.
 *      Identifiability: at small slips y ~ C s / R_z whatever mu is (dy/dmu ~ (k s)^2 / 2), so
 *      mu's information stays small. The information of the recent samples (with the same
 *      forgetting) is accumulated at the larger of the estimate and the prior (a low mu bends
 *      the law sooner and would otherwise look identifiable by its own choice); the standard
 *      deviation it gives with the prior is reported, and the soil is "identifiable" when it is
 *      at most mu_std_max. Otherwise the controller input uses the fallback
 *      rule: mu = mu_fallback (a conservative prior), k = C / (mu_fallback R_z) (the observed
 *      slope kept), r0 as estimated. The controller input's r0 is scaled by V_x / v_i (the
 *      optimizer has one vehicle speed; each wheel keeps its own path).
 *
 * Real-time core: libm only, caller-owned fixed-size structs, no allocation, no globals, a
 * bounded number of operations per sample (O(n), 3x3 matrices).
 */
#ifndef VDS_ESTIMATOR_H
#define VDS_ESTIMATOR_H

#include "vds/controller.h"
#include "vds/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Longest ground-speed latency the estimator can take, in samples. */
#define VDS_EST_MAX_DELAY 256

/** Settings (vds_estimator_params_default gives the documented defaults). */
typedef struct {
    double dt_s;                 /**< sample period [s] (default 0.001: 1 kHz) */
    double counts_per_rev;       /**< encoder counts per wheel revolution (default 1024) */
    double wheel_inertia_kg_m2;  /**< J per wheel (default: the vehicle's dynamics) */
    double q_force_N;            /**< wheel observer: force random walk [N per sqrt(s)] (default 3000) */
    double q_omega_rad_s;        /**< wheel observer: speed process noise [rad/s per sqrt(s)] (default 0.5) */
    double sigma_torque_N_m;     /**< torque noise (default 3 % of the wheel's static load times r0) */
    double sigma_ax_m_s2;        /**< IMU a_x noise per sample [m/s^2] (default 0.05): the speed
                                      prediction's variance grows by (sigma_ax dt)^2 per sample */
    double q_bias_m_s3;          /**< accelerometer bias random walk [m/s^2 per sqrt(s)] (default 0.002) */
    double sigma_ground_m_s;     /**< ground speed noise (default 0.05) */
    int ground_delay_samples;    /**< ground speed latency in samples (default 100: 0.1 s at 1 kHz) */
    double free_torque_N_m;      /**< a wheel with |T| below this rolls free (default 2 % of F_max r) */
    double sigma_free_m_s;       /**< a free-rolling wheel's speed as a measurement of V (default 0.05) */
    double forgetting;           /**< traction least squares: forgetting factor per update (default 0.99) */
    double linear_y_max;         /**< F / (mu R_z) below which a sample feeds step a (default 0.5) */
    double r0_std_prior_rel;     /**< step a: prior std of r0, relative to the nominal (default 0.02) */
    double slope_std_prior_rel;  /**< step a: prior std of r0 / C, relative (default 0.5) */
    double f_sum_tau_s;          /**< time constant of the resistance's low-pass [s] (default 0.3;
                                      0: none) */
    double sigma_r_rel;          /**< noise of V / omega relative to r0 (default 0.003) */
    int traction_every;          /**< a traction update every this many samples (default 10: 100 Hz) */
    double sigma_y;              /**< traction least squares: noise of y = F / R_z [-] (default 0.02) */
    double mu_prior, k_prior;    /**< priors of the traction parameters (default: the vehicle's) */
    double mu_std_prior;         /**< prior standard deviation of mu (default 0.3) */
    double mu_std_max;           /**< identifiable when the std of mu is below this (default 0.05) */
    double mu_fallback;          /**< the conservative mu when not identifiable (default 0.8 mu_prior) */
} vds_estimator_params;

/** One sensor sample. */
typedef struct {
    double counts[VDS_MAX_WHEELS];     /**< cumulative encoder counts (whole numbers) */
    double torque_N_m[VDS_MAX_WHEELS]; /**< measured motor torque at the wheel [N m] */
    double a_x_m_s2, a_y_m_s2;         /**< IMU accelerations [m/s^2] */
    double yaw_rate_rad_s;             /**< IMU yaw rate [rad/s] */
    int ground_valid;                  /**< 1: ground_speed_m_s is a new (delayed) measurement */
    double ground_speed_m_s;           /**< ground speed [m/s], measured ground_delay_samples ago */
} vds_sensor_sample;

/** The estimate after a sample. Never NaN or Inf. */
typedef struct {
    double V_x_m_s, V_std_m_s;         /**< vehicle speed and its standard deviation */
    double a_x_bias_m_s2;              /**< accelerometer bias */
    double omega_rad_s[VDS_MAX_WHEELS];/**< wheel speeds */
    double F_x_N[VDS_MAX_WHEELS];      /**< circumferential forces */
    double v_path_m_s[VDS_MAX_WHEELS]; /**< each wheel centre's speed: V_x - side yaw_rate B / 2 */
    double s[VDS_MAX_WHEELS];          /**< slips s = 1 - v_path / (omega r0) */
    double R_z_N[VDS_MAX_WHEELS];      /**< normal loads */
    double F_sum_N;                    /**< resistance to motion */
    double mu_px[VDS_MAX_WHEELS], k[VDS_MAX_WHEELS], r0_m[VDS_MAX_WHEELS];
    double mu_std[VDS_MAX_WHEELS];     /**< standard deviation of mu from the recent information */
    double slope_N[VDS_MAX_WHEELS];    /**< mu k R_z: the force per unit slip at s = 0 */
    int identifiable[VDS_MAX_WHEELS];  /**< 1: mu_std <= mu_std_max */
    unsigned samples;                  /**< samples taken so far */
} vds_estimate;

typedef struct {
    unsigned magic;
    vds_estimator_params p;
    size_t n;
    /* the vehicle as needed */
    double mass_kg, h_cg_m, tread_m, R_z0_N[VDS_MAX_WHEELS], r_nom_m[VDS_MAX_WHEELS];
    double x_rel_m[VDS_MAX_WHEELS];    /* wheel's axle distance from the mean axle position */
    double sum_x2_m2;                  /* sum over axles of x_rel^2 (rigid-beam transfer) */
    int side[VDS_MAX_WHEELS];          /* +1 left, -1 right, 0 center */
    double axle_share[VDS_MAX_WHEELS]; /* wheel's share of its axle's lateral transfer */
    /* wheel observers: state (theta, omega, F) and covariance, per wheel */
    double w_x[VDS_MAX_WHEELS][3], w_P[VDS_MAX_WHEELS][3][3];
    double counts0[VDS_MAX_WHEELS];
    int started;
    /* speed filter: (V, b) and covariance; the history of V for the delayed measurement */
    double V, b, P[2][2];
    double V_hist[VDS_EST_MAX_DELAY];
    unsigned hist_pos;
    /* traction per wheel: the linear regime's (r0, r0 / C) and covariance; mu and its variance */
    double lin[VDS_MAX_WHEELS][2], lin_info[VDS_MAX_WHEELS][2][2], lin_eta[VDS_MAX_WHEELS][2];
    double F_sum_f, F_sum_gain;        /* the low-passed resistance */
    unsigned long F_sum_n;
    double acc_n, acc_V, acc_yaw, acc_omega[VDS_MAX_WHEELS], acc_F[VDS_MAX_WHEELS], acc_R[VDS_MAX_WHEELS];
    double mu[VDS_MAX_WHEELS], muP[VDS_MAX_WHEELS];
    double y_peak[VDS_MAX_WHEELS];     /* the largest F / R_z seen lately (a lower bound of mu) */
    double mu_info[VDS_MAX_WHEELS];    /* information on mu lately, at max(mu, mu_prior) */
    vds_estimate last;
} vds_estimator;

/** The defaults above for vehicle spec and sample period dt_s. VDS_OK or VDS_ERR_INVALID. */
vds_status vds_estimator_params_default(const vds_vehicle_spec *spec, double dt_s,
                                        vds_estimator_params *p);

/**
 * Sets the estimator up for vehicle spec (its dynamics section gives J and h_cg; without them
 * the call fails with VDS_ERR_INVALID naming nothing: give them in p). The speed starts at
 * initial_speed_m_s. VDS_OK or VDS_ERR_INVALID (NULL, a vehicle or settings out of range).
 */
vds_status vds_estimator_init(vds_estimator *e, const vds_vehicle_spec *spec,
                              const vds_estimator_params *p, double initial_speed_m_s);

/**
 * One sample. Checks e (initialized) and every input (finite; counts whole). A bad sample is
 * rejected (VDS_ERR_INVALID) and out holds the last estimate. VDS_OK otherwise.
 */
vds_status vds_estimator_update(vds_estimator *e, const vds_sensor_sample *z, vds_estimate *out);

/**
 * The controller's input from an estimate, with the fallback rule for wheels whose soil is not
 * identifiable (mu = mu_fallback, k = slope / (mu_fallback R_z)); omega0_rad_s is the
 * transfer-case reference the caller commands. VDS_OK or VDS_ERR_INVALID.
 */
vds_status vds_estimate_to_input(const vds_estimator *e, const vds_estimate *est,
                                 double omega0_rad_s, vds_controller_input *in);

#ifdef __cplusplus
}
#endif
#endif
