/**
 * @file qs_driveline.h
 * @brief The quasi-static drivelines behind one per-step interface: given the conditions of an
 *        instant (omega_0, F_sum, the soil under each wheel), each driveline gives its state.
 *
 * Drivelines (docs/simulation.md):
 *   open        three open differentials of unity ratio: equal torques (vds_open_differential)
 *   locked      every wheel at u_fd, kinematically rigid (Eq. 26 with u_i = u_fd)
 *   equal-slip  every wheel at one common slip s (sum F_i(s) = F_sum), the wheel speeds set by
 *               the same budget as the VDS: the strongest simple electric baseline (equal power
 *               gives equal slip for a common k, Wong 1970)
 *   vds         the optimizer through vds_controller, the path a vehicle computer runs
 *
 * Motor limits apply to every driveline. The electric ones (equal-slip, vds) have one motor
 * per wheel with the vehicle file's limits. The mechanical ones (open, locked) have one central
 * motor with the wheels' limits summed: sum |T_i| <= sum T_max,i, sum T_i omega_i <= sum P_max,i,
 * and its speed omega_0 / u_fd (the mean wheel speed through the final drive) at most the mean
 * of the omega_max,i. A step that traction alone could carry but the motors cannot is
 * VDS_MOTOR_LIMITED, distinct from VDS_IMMOBILIZED (traction).
 *
 * Budgets (what is held equal): ratio-sum and mean-speed hold a fixed U or K; power holds the
 * reference driveline's wheel power at each instant (open differentials, or locked ratios),
 * passed in by the caller as power_budget_W.
 *
 * Not part of the real-time core (it is the simulation's view); it calls the core only.
 */
#ifndef VDS_QS_DRIVELINE_H
#define VDS_QS_DRIVELINE_H

#include "vds/controller.h"
#include "vds/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum {
    VDS_QS_OPEN = 0,
    VDS_QS_LOCKED = 1,
    VDS_QS_EQUAL_SLIP = 2,
    VDS_QS_VDS = 3
} vds_qs_kind;

/** "open", "locked", "equal-slip", "vds". */
const char *vds_qs_kind_name(vds_qs_kind kind);

/** Bits of a step's limit flags: which motor limit decided (or was violated). */
enum {
    VDS_LIMIT_TORQUE = 1u << 0,
    VDS_LIMIT_SPEED = 1u << 1,
    VDS_LIMIT_POWER = 1u << 2
};

typedef struct {
    vds_qs_kind kind;
    const vds_vehicle_spec *spec;
    vds_normalization norm;  /**< equal-slip and vds */
    vds_opt_problem problem; /**< equal-slip and vds: budget, bounds, per-wheel limits */
    vds_controller ctl;      /**< vds */
    double T_sum_max_N_m, P_sum_max_W, omega0_max_rad_s; /**< central motor (open, locked) */
} vds_qs_driveline;

/**
 * Sets a driveline up for vehicle spec (kept by pointer: it must outlive d). For equal-slip and
 * vds, norm and target (U or K; NAN = the default n u_fd or n / u_fd; ignored for power) set
 * the budget, no_skid the skid rule of the VDS.
 * @return VDS_OK or VDS_ERR_INVALID.
 */
vds_status vds_qs_driveline_init(vds_qs_driveline *d, vds_qs_kind kind,
                                 const vds_vehicle_spec *spec, vds_normalization norm,
                                 double target, int no_skid);

/**
 * The driveline's state at one instant.
 * @param[in]  instant         the model's vehicle at the instant (omega_0, F_sum, the soil)
 * @param[in]  power_budget_W  power normalization: this instant's budget [W] (> 0)
 * @param[out] out             the state (Eqs. 3-30)
 * @param[out] limits          VDS_LIMIT_* bits of the limits that decided; may be NULL
 * @return VDS_OK, VDS_IMMOBILIZED, VDS_MOTOR_LIMITED, VDS_INFEASIBLE, VDS_NO_EQUILIBRIUM, or an
 *         error status.
 */
vds_status vds_qs_driveline_step(vds_qs_driveline *d, const vds_vehicle *instant,
                                 double power_budget_W, vds_state *out, unsigned *limits);

#ifdef __cplusplus
}
#endif
#endif
