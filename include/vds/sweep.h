/**
 * @file sweep.h
 * @brief The paper's mechanical-driveline study: Table 1 cases, Figs. 2-6, Table 2.
 *
 * The swept ratios apply to two groups of axles: every wheel on an axle of group 1 gets u_1,
 * every wheel on an axle of group 2 gets u_2, wheels on other axles keep u_fd (the outputs say
 * which). The default groups are axle 1 and axle 2 (the paper's front and rear axle); `vds
 * sweep --axles 1,2:3,4` sweeps axles 1 and 2 as u_1 and axles 3 and 4 as u_2.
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
    unsigned group[2]; /**< bit a - 1: axle a gets u_1 (group[0]) or u_2 (group[1]); default
                            axle 1 and axle 2 */
} vds_sweep;

/** The paper's sweep for a case: p from 0.1 u_fd to 2 u_fd, Case III sum 2.1 u_fd, groups
 *  axle 1 and axle 2. */
vds_sweep vds_sweep_paper(const vds_vehicle_spec *spec, vds_sweep_case which);

/** Checks that the vehicle has wheels on axles 1 and 2; 0 if so, -1 if not. */
int vds_sweep_check_axles(const vds_vehicle_spec *spec);

/** Checks that each of the sweep's groups is non-empty, that they share no axle and that each
 *  of their axles carries a wheel of the vehicle; 0 if so, -1 if not. */
int vds_sweep_check_groups(const vds_vehicle_spec *spec, const vds_sweep *sw);

/** The axles with wheels that are in neither group (they keep u_fd), as bits (a - 1). */
unsigned vds_sweep_held_axles(const vds_vehicle_spec *spec, const vds_sweep *sw);

/**
 * Parses the groups of `--axles`: "A[,A...]:B[,B...]" with axle numbers 1 .. n_axles, e.g.
 * "1:2" (the default) or "1,2:3,4". Returns 0 and sets group[0], group[1]; or -1 with a
 * message into err[cap] saying what is wrong and what is allowed.
 */
int vds_sweep_parse_groups(const char *text, int n_axles, unsigned group[2], char *err,
                           size_t cap);

/** The axles of a bit set as text ("1, 2"); "none" for an empty set. Returns buf. */
const char *vds_axle_list(unsigned axles, char *buf, size_t cap);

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

/** The same over the wheels of every axle in a bit set (a sweep group). */
vds_axle_values vds_group_summary(const vds_vehicle_spec *spec, const vds_state *st,
                                  unsigned axles);

/** The maximum of eta_vmp along a sweep. */
typedef struct {
    vds_status status;   /**< VDS_OK, or the status everywhere on the grid if never OK */
    double p;            /**< the swept parameter at the maximum */
    double u1, u2;       /**< axle ratios there */
    double eta_vmp, s_dv;
    double s1, s2;       /**< the groups' mean slippages there */
    int at_bound;        /**< 1 if the maximum is at an end of the range */
} vds_sweep_optimum;

/**
 * Maximum of eta_vmp along the sweep: a scan over `points` values brackets it,
 * then Brent's method (GSL) refines it to tol_p in p.
 */
vds_sweep_optimum vds_sweep_maximize(const vds_vehicle_spec *spec, const vds_sweep *sw,
                                     int points, double tol_p);

/** A ratio at which a group's circumferential force changes sign. */
typedef struct {
    int group; /**< 1 or 2 (with the default groups: the axle number) */
    double p;  /**< swept parameter where F_axle = 0 */
    double u1, u2;
} vds_zero_force;

/**
 * Zero-force ratios of groups 1 and 2 along the sweep: sign changes on a scan of
 * `points` values, each refined by Brent's root finder (GSL) to tol_p.
 * @return number found (at most max_out written)
 */
int vds_sweep_zero_forces(const vds_vehicle_spec *spec, const vds_sweep *sw, int points,
                          double tol_p, vds_zero_force *out, int max_out);

#ifdef __cplusplus
}
#endif
#endif
