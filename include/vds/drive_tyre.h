/**
 * @file drive_tyre.h
 * @brief Tyre-soil forces of the time-domain vehicle (vds drive): the project's traction law
 *        (Eq. 25) under combined longitudinal and lateral slip, and the relaxation of both slips.
 *
 * Slips (docs/dynamics.md, "Tyre"). s is the paper's slippage s = (V_t - v_l) / |V_t| with the
 * rolling speed V_t = omega r and the contact point's speed v_l along the wheel; alpha is the
 * lateral slip v_c / |v_l| (the tangent of the slip angle; v_c the contact point's speed across
 * the wheel, positive to the left). Both are states that relax (first order, lengths sigma_x,
 * sigma_y):
 *   sigma_x ds/dt     = (V_t - v_l) - |V_t| s          (steady state: the paper's s)
 *   sigma_y dalpha/dt = v_c - |v_l| alpha              (steady state: v_c / |v_l|)
 * Neither divides by a speed, so both hold through zero speed and wheel lock (at rest a slip
 * state is a tyre deflection, a spring).
 *
 * Combined force (similarity method). The lateral slip is scaled so that the initial slopes
 * agree, a = alpha C_alpha / G'(0), where G is Eq. (25) for s >= 0 with the wheel's mu_px, R_z
 * and k; with the combined slip S = sqrt(s^2 + a^2):
 *   F_x = G(S) s / S,   F_y = -G(S) a / S,   |F| = G(S) <= mu_px R_z.
 * With a = 0 this is Eq. (25) exactly; for small alpha, F_y = -C_alpha alpha.
 *
 * Not part of the real-time core.
 */
#ifndef VDS_DRIVE_TYRE_H
#define VDS_DRIVE_TYRE_H

#include "vds/traction.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The force on a tyre and the partial derivative the implicit wheel update needs. */
typedef struct {
    double F_x_N;    /**< along the wheel [N] (driving > 0) */
    double F_y_N;    /**< across the wheel [N] (to the left > 0) */
    double dFx_ds_N; /**< dF_x/ds at fixed alpha [N per unit slip] */
} vds_tyre_force;

/**
 * Forces at slips (s, alpha) for the law `t` (mu_px, R_z and k under the wheel) and cornering
 * stiffness C_alpha [N/rad] (> 0). NULL out: nothing; NULL t: NAN forces.
 */
void vds_tyre_forces(const vds_traction *t, double C_alpha_N_rad, double s, double alpha,
                     vds_tyre_force *out);

/**
 * Largest |s| a slip state reaches: beyond it the law is saturated (G within 6e-6 of mu R_z),
 * the contact slides and the deflection stops growing. max(1, 12 / k); NAN for NULL t.
 */
double vds_tyre_slip_limit(const vds_traction *t);

/**
 * Coefficients of the backward-Euler longitudinal relaxation step: with the rolling speed's
 * magnitude taken at the start of the step, s1 = p + q omega1 for the wheel speed omega1 at
 * the end of the step (before the sliding limit).
 * @param s0          slip state at the start of the step
 * @param omega0      wheel speed at the start of the step [rad/s]
 * @param r_m         rolling radius [m]
 * @param v_l_m_s     contact point speed along the wheel [m/s]
 * @param sigma_x_m   relaxation length [m], > 0
 * @param dt_s        step [s]
 * NULL p or q: nothing.
 */
void vds_tyre_relax_coefficients(double s0, double omega0, double r_m, double v_l_m_s,
                                 double sigma_x_m, double dt_s, double *p, double *q);

/** Backward-Euler lateral relaxation step: alpha1 from alpha0 and the end-of-step speeds. */
double vds_tyre_relax_lateral(double alpha0, double v_c_m_s, double v_l_m_s, double sigma_y_m,
                              double dt_s);

#ifdef __cplusplus
}
#endif
#endif
