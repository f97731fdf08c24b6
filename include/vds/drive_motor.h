/**
 * @file drive_motor.h
 * @brief Motors of the time-domain vehicle: a first-order torque lag and the torque, speed and
 *        driving-power limits of the vehicle file, for a wheel motor or the central motor of a
 *        mechanical driveline (the wheels' limits summed).
 *
 * Torques and speeds are at the wheel (for the central motor: the sum of the wheel torques and
 * the mean wheel speed, so that torque times speed is its power). Limits, applied to the
 * command and again to the lagged torque (an inverter limits its current at once):
 *   |T| <= T_max;  T omega <= P_max (driving power; braking is not limited);
 *   driving torque falls linearly to zero between 0.98 omega_max and omega_max.
 * Lag: T' = (T_cmd - T) / tau, stepped exactly for a command held over the step.
 *
 * Not part of the real-time core.
 */
#ifndef VDS_DRIVE_MOTOR_H
#define VDS_DRIVE_MOTOR_H

#include "vds/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    double T_max_N_m;       /**< HUGE_VAL = none */
    double omega_max_rad_s; /**< HUGE_VAL = none */
    double P_max_W;         /**< HUGE_VAL = none */
    double tau_s;           /**< first-order lag [s], >= 0 (0: none) */
} vds_motor;

/** The motor of wheel i of the vehicle; a NULL veh or i >= veh->model.n gives a motor with
 *  every limit 0 (no torque). */
vds_motor vds_motor_of_wheel(const vds_vehicle_spec *veh, size_t i);
/** The central motor: every wheel's torque and power limit summed, the lowest speed limit
 *  (NULL veh: every limit 0). */
vds_motor vds_motor_central(const vds_vehicle_spec *veh);

/** The torque T [N m] after the limits at speed omega [rad/s] (NAN for NULL m). */
double vds_motor_limit(const vds_motor *m, double T_N_m, double omega_rad_s);

/**
 * One step of the lag: returns the torque at the end of a step dt [s] for the command T_cmd
 * held over it, limits applied to the command and to the result (NAN for NULL m).
 */
double vds_motor_step(const vds_motor *m, double T_N_m, double T_cmd_N_m, double omega_rad_s,
                      double dt_s);

#ifdef __cplusplus
}
#endif
#endif
