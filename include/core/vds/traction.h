/**
 * @file traction.h
 * @brief Traction laws: circumferential wheel force as a function of tire slippage.
 *
 * A traction law maps the tire slippage s [-] of a wheel to its circumferential
 * force F_x [N]. Every law offered here is odd in s (a skidding wheel, s < 0,
 * brakes with the mirror image of the driving characteristic), strictly
 * increasing, concave for s >= 0, and bounded by mu_px R_z. New laws are added
 * as a new enumerator and one case in each function of traction.c.
 *
 * Real-time core: libm only, no allocation, no global state.
 */
#ifndef VDS_TRACTION_H
#define VDS_TRACTION_H

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    /** Eq. (17)/(25): F = sign(s) mu_px R_z (1 - exp(-k |s|)). */
    VDS_TRACTION_EXPONENTIAL = 0
} vds_traction_law;

/** Parameters of one wheel's traction characteristic. */
typedef struct {
    vds_traction_law law;
    double mu_px; /**< peak friction coefficient [-], > 0 */
    double R_z_N; /**< normal load [N], > 0 */
    double k;     /**< shape coefficient of the law [-], > 0 */
} vds_traction;

/** Name of a law as used in vehicle files ("exponential"); NULL if unknown. */
const char *vds_traction_law_name(vds_traction_law law);

/**
 * Circumferential force F_x [N] at slippage s [-] (Eq. 25).
 * @param[in]  t      law and parameters
 * @param[in]  s      tire slippage [-]
 * @param[out] dF_ds  derivative dF_x/ds [N] if not NULL
 */
double vds_traction_force(const vds_traction *t, double s, double *dF_ds);

/**
 * Ratios of the law in a form that neither overflows nor underflows, for the optimizer:
 * ln(dF/ds), F / (dF/ds) [-] and (d2F/ds2) / (dF/ds) [-] at slippage s.
 */
void vds_traction_ratios(const vds_traction *t, double s, double *log_dF, double *F_over_dF,
                         double *d2F_over_dF);

/**
 * Inverse law: the slippage s [-] at which the wheel develops force F_x [N].
 * Defined for |F_x| < mu_px R_z; returns +/-HUGE_VAL at or beyond the bound.
 */
double vds_traction_slip(const vds_traction *t, double F_x_N);

/**
 * Slippage s >= 0 at which dF_x/ds equals slope_N [N per unit slip]; 0 if the
 * slope at s = 0 is already below slope_N. Used by the optimizer.
 */
double vds_traction_slip_at_slope(const vds_traction *t, double slope_N);

#ifdef __cplusplus
}
#endif
#endif
