/**
 * @file controller.h
 * @brief The VDS as a vehicle computer runs it: one call per control step.
 *
 * A caller-owned struct (no allocation, no globals, bounded time: vds_optimize's caps), set up
 * once with the vehicle's nominal parameters and the optimization problem, then updated every
 * step with the current estimates. Inputs are checked at the boundary: a non-finite or
 * out-of-range input, or a step whose solve fails (immobilized, infeasible), leaves the outputs
 * at the last valid ones and flags it. Before the first valid step the held output is the
 * conventional one: every u_i = u_fd, omega_i = omega_0 / u_fd with the omega_0 given at init,
 * zero torque.
 *
 * Real-time core: libm only.
 */
#ifndef VDS_CONTROLLER_H
#define VDS_CONTROLLER_H

#include "vds/optimize.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Per-step estimates. */
typedef struct {
    double mu_px[VDS_MAX_WHEELS];  /**< peak friction under each wheel [-], > 0 */
    double r0_m[VDS_MAX_WHEELS];   /**< rolling radius in the driven mode [m], > 0 */
    double F_sum_N;                /**< total resistance to motion [N], finite */
    double omega0_rad_s;           /**< transfer-case (reference) speed [rad/s], > 0 */
} vds_controller_input;

/** Per-step commands. Never NaN or Inf. */
typedef struct {
    vds_status status;     /**< this step's outcome: VDS_OK, or why the output is held */
    int held;              /**< 1: the commands are the last valid ones */
    unsigned rejected;     /**< steps rejected or failed so far */
    double u[VDS_MAX_WHEELS];           /**< virtual gear ratios [-] */
    double omega_rad_s[VDS_MAX_WHEELS]; /**< motor speed commands at the wheels [rad/s] */
    double torque_N_m[VDS_MAX_WHEELS];  /**< expected wheel torques [N m] */
    double eta_vmp;        /**< expected mobility index (0 while none is valid) */
    double V_x_m_s;        /**< expected vehicle speed [m/s] (0 while none is valid) */
} vds_controller_output;

typedef struct {
    vds_vehicle nominal;          /**< vehicle as set up */
    vds_opt_problem problem;      /**< normalization and constraints */
    int power_from_open;          /**< power normalization: reference from open differentials */
    vds_opt_warm warm;
    vds_controller_output last;   /**< last valid commands */
} vds_controller;

/**
 * Sets the controller up. For the power normalization with problem->power_W <= 0 the reference
 * is recomputed every step as the open differentials' power in the step's conditions.
 * @return VDS_OK or VDS_ERR_INVALID (the vehicle or the problem is not valid).
 */
vds_status vds_controller_init(vds_controller *c, const vds_vehicle *nominal,
                               const vds_opt_problem *problem);

/** One control step. Returns out->status. */
vds_status vds_controller_update(vds_controller *c, const vds_controller_input *in,
                                 vds_controller_output *out);

#ifdef __cplusplus
}
#endif
#endif
