/**
 * @file drive_driver.h
 * @brief The driver of the time-domain vehicle: what each mode holds equal, as a demand
 *        (transfer-case speed omega_0 and power) for the drivelines.
 *
 * Modes (docs/dynamics.md, "Modes"):
 *   fixed-omega0  omega_0 is the vehicle's (the paper's setting); the VDS uses ratio-sum.
 *   speed         a PI driver on the vehicle speed error (relative) scales a demand factor
 *                 lambda around 1: omega_0 = lambda omega_0,ff and P = lambda P_ff, the
 *                 feed-forwards being the locked driveline's quasi-static values at the target
 *                 speed on the nominal soil. Mechanical and ev drivelines follow omega_0, the
 *                 VDS (power normalization) follows P.
 *   power         integral action on the motors' total power (its mean over each 10 ms,
 *                 low-passed with 0.5 s; P_ff = the budget): every driveline's motors deliver
 *                 the budget on average.
 * The driver acts at 100 Hz (held between updates).
 *
 * Not part of the real-time core.
 */
#ifndef VDS_DRIVE_DRIVER_H
#define VDS_DRIVE_DRIVER_H

#include "vds/drive_driveline.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct {
    vds_drive_mode mode;
    double target;             /**< speed [m/s] or power [W] */
    double omega0_ff_rad_s, P_ff_W;
    double kp, ki, integral;   /**< on the relative error */
    long period;
    double dt_update_s;
    double lambda;
    double dt_s, E_period_J, P_filtered_W, filter_a; /**< power mode: mean power, low-passed */
    vds_drive_demand demand;
} vds_driver;

/**
 * Sets the driver up. omega0_nominal and P_nominal are the locked driveline's quasi-static
 * transfer-case speed and power at the vehicle's omega_0, V_nominal its speed there. NULL d:
 * nothing.
 */
void vds_driver_init(vds_driver *d, vds_drive_mode mode, double target, double omega0_nominal,
                     double V_nominal, double P_nominal, double dt_s);

/** Called every step with the vehicle speed and the motors' power of the last step; updates
 *  the demand every 10 ms (rounded to whole steps). NULL d: nothing. */
void vds_driver_step(vds_driver *d, long step, double V_m_s, double P_motor_W);

#ifdef __cplusplus
}
#endif
#endif
