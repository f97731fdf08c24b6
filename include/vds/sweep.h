/**
 * @file sweep.h
 * @brief The paper's mechanical-driveline study: Table 1 cases, Figs. 2-6, Table 2.
 *
 * The swept ratios apply to the first two axles: every wheel with axle number 1
 * gets u_1, every wheel with axle number 2 gets u_2, other axles keep u_fd.
 *   Case I:   u_1 swept, u_2 = u_fd.
 *   Case II:  u_1 = u_fd, u_2 swept.
 *   Case III: u_1 swept, u_2 = sum - u_1 with sum = 2.1 u_fd (the reading that
 *             reproduces Table 2; see docs/model.md).
 * The swept parameter p is u_1 in Cases I and III and u_2 in Case II.
 *
 * Not part of the real-time core (uses GSL's minimizer and root solver).
 * GSL's default error handler aborts: the vds program turns it off with
 * gsl_set_error_handler_off(); library users should do the same.
 */
#ifndef VDS_SWEEP_H
#define VDS_SWEEP_H

#include "vds/model.h"
#include "vds/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum { VDS_CASE_I = 1, VDS_CASE_II = 2, VDS_CASE_III = 3 } vds_sweep_case;

/** One sweep: the case, the range of the swept parameter p and the Case III sum. */
typedef struct {
    vds_sweep_case which;
    double p_min;     /**< first value of p; default 0.1 u_fd */
    double p_max;     /**< last value of p; default 2 u_fd */
    double ratio_sum; /**< Case III: u_1 + u_2; default 2.1 u_fd */
} vds_sweep;

/** The paper's sweep for a case: p from 0.1 u_fd to 2 u_fd, Case III sum 2.1 u_fd. */
vds_sweep vds_sweep_paper(const vds_vehicle_spec *spec, vds_sweep_case which);

/** Checks that the vehicle has wheels on axles 1 and 2; 0 if so, -1 if not. */
int vds_sweep_check_axles(const vds_vehicle_spec *spec);

/** u_1 and u_2 at swept parameter p. */
void vds_sweep_axle_ratios(const vds_sweep *sw, double u_fd, double p, double *u1, double *u2);

/** Per-wheel ratios at swept parameter p (n values into u). */
void vds_sweep_ratios(const vds_sweep *sw, const vds_vehicle_spec *spec, double p, double *u);

/** The k-th of `points` equally spaced values of p from p_min to p_max. */
double vds_sweep_grid_point(const vds_sweep *sw, int k, int points);

/** The model (vds_evaluate) at swept parameter p. */
vds_status vds_sweep_evaluate(const vds_vehicle_spec *spec, const vds_sweep *sw, double p,
                              vds_state *st);

/** Axle summary of a state: mean m_H and s of the axle's wheels, sum of their forces. */
typedef struct {
    double m_H, s, F_x_N;
} vds_axle_values;

/** Values of axle a (1-based) in state st. */
vds_axle_values vds_axle_summary(const vds_vehicle_spec *spec, const vds_state *st, int axle);

/** The maximum of eta_vmp along a sweep. */
typedef struct {
    vds_status status;   /**< VDS_OK, or the status everywhere on the grid if never OK */
    double p;            /**< the swept parameter at the maximum */
    double u1, u2;       /**< axle ratios there */
    double eta_vmp, s_dv;
    double s1, s2;       /**< axle slippages there */
    int at_bound;        /**< 1 if the maximum is at an end of the range */
} vds_sweep_optimum;

/**
 * Maximum of eta_vmp along the sweep: a scan over `points` values brackets it,
 * then Brent's method (GSL) refines it to tol_p in p.
 */
vds_sweep_optimum vds_sweep_maximize(const vds_vehicle_spec *spec, const vds_sweep *sw,
                                     int points, double tol_p);

/** A ratio at which an axle's circumferential force changes sign. */
typedef struct {
    int axle;  /**< 1 or 2 */
    double p;  /**< swept parameter where F_axle = 0 */
    double u1, u2;
} vds_zero_force;

/**
 * Zero-force ratios of axles 1 and 2 along the sweep: sign changes on a scan of
 * `points` values, each refined by Brent's root finder (GSL) to tol_p.
 * @return number found (at most max_out written)
 */
int vds_sweep_zero_forces(const vds_vehicle_spec *spec, const vds_sweep *sw, int points,
                          double tol_p, vds_zero_force *out, int max_out);

#ifdef __cplusplus
}
#endif
#endif
