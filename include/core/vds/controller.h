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

/** Ranges of the per-step inputs (the model's domain, model.h); an input outside them is
 *  rejected and the output held. R_z_N and k may also be 0 (the nominal value). */
#define VDS_CTL_MU_MAX VDS_MU_MAX           /**< mu_px in [1e-4, 5] */
#define VDS_CTL_R0_MIN_M VDS_R0_MIN_M       /**< r0_m in [1e-3, 20] m */
#define VDS_CTL_R0_MAX_M VDS_R0_MAX_M
#define VDS_CTL_F_SUM_MAX_N VDS_F_SUM_MAX_N /**< |F_sum_N| <= 1e9 N */
#define VDS_CTL_OMEGA0_MIN VDS_OMEGA0_MIN   /**< omega0_rad_s in [1e-8, 1e8] rad/s */
#define VDS_CTL_OMEGA0_MAX VDS_OMEGA0_MAX
#define VDS_CTL_POWER_MAX_W 1e9             /**< power_W 0 (reference) or in (0, 1e9] W */

/** Per-step estimates (or, for the oracle of the time-domain vehicle, the true values). */
typedef struct {
    double mu_px[VDS_MAX_WHEELS];  /**< peak friction under each wheel [-] */
    double r0_m[VDS_MAX_WHEELS];   /**< rolling radius in the driven mode [m] */
    double R_z_N[VDS_MAX_WHEELS];  /**< normal load [N]; 0 = the nominal vehicle's */
    double k[VDS_MAX_WHEELS];      /**< traction-law coefficient [-]; 0 = the nominal one */
    double F_sum_N;                /**< total resistance to motion [N] */
    double omega0_rad_s;           /**< transfer-case (reference) speed [rad/s] */
    double power_W;                /**< power normalization with a per-step budget (the problem's
                                        power_W <= 0): this step's budget [W]; 0 = the open
                                        differentials' power in the step's conditions (the
                                        locked driveline's where they are immobilized) */
} vds_controller_input;

/** An input with every wheel at the nominal vehicle's values (a starting point for callers). */
void vds_controller_input_nominal(const vds_vehicle *nominal, vds_controller_input *in);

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
    double power_ref_W;    /**< power normalization: the reference used this step [W] */
    vds_state state;       /**< the model at the commands (slips, forces, powers); zero until
                                the first valid step */
} vds_controller_output;

typedef struct {
    unsigned magic;               /**< set by vds_controller_init; checked by every update */
    vds_vehicle nominal;          /**< vehicle as set up */
    vds_opt_problem problem;      /**< normalization and constraints */
    int power_from_open;          /**< power normalization: reference from open differentials */
    vds_opt_warm warm;
    vds_controller_output last;   /**< last valid commands */
} vds_controller;

/**
 * Sets the controller up. For the power normalization with problem->power_W <= 0 the budget is
 * set every step: the input's power_W when it is > 0, else the open differentials' wheel power
 * in the step's conditions, or the locked driveline's (every u_i = u_fd) where the open
 * differentials are immobilized.
 * @return VDS_OK, or VDS_ERR_INVALID (a NULL pointer, or the vehicle or problem is not valid;
 *         c is then marked not initialized).
 */
vds_status vds_controller_init(vds_controller *c, const vds_vehicle *nominal,
                               const vds_opt_problem *problem);

/**
 * The power normalization's default budget in the conditions v: the open differentials' wheel
 * power, or the locked driveline's (every u_i = u_fd) where the open differentials are
 * immobilized (traction only, before motor limits). VDS_OK, or the locked driveline's status.
 */
vds_status vds_controller_power_reference(const vds_vehicle *v, double *P_W);

/**
 * One control step. Checks c (initialized by vds_controller_init, wheel count in range) and
 * every input against the ranges above before using them.
 * @return out->status: VDS_OK; VDS_ERR_INVALID for a bad input or controller (out holds the
 *         last valid commands); the optimizer's status when the step cannot be solved
 *         (VDS_IMMOBILIZED, VDS_INFEASIBLE, ...), with the last valid commands held.
 *         With c or out NULL: VDS_ERR_INVALID and nothing is written.
 */
vds_status vds_controller_update(vds_controller *c, const vds_controller_input *in,
                                 vds_controller_output *out);

#ifdef __cplusplus
}
#endif
#endif
