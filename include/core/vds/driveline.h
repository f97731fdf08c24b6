/**
 * @file driveline.h
 * @brief Conventional drivelines to compare the VDS with.
 *
 * Open differentials of unity ratio (the paper's "conventional driveline", three open
 * differentials for a 4x4) split the torque equally: T_i = T for every wheel, so
 * F_i = T / r_i^0 and sum F_i = F_sum give T = F_sum / sum(1 / r_i^0). Each wheel's slippage
 * follows from the inverse traction law, its speed from V_x = omega_i r_i^0 (1 - s_i), and the
 * transfer-case input speed is u_fd times the mean wheel speed:
 *   omega_0 / u_fd = (1/n) sum omega_i  =>  V_x = n (omega_0 / u_fd) / sum(1 / (r_i^0 (1 - s_i))).
 * For a 4x4 with a centre differential between two axle differentials the mean of the two axle
 * means is the mean of the four wheels, so this is exact for the paper's vehicle.
 * When a wheel cannot carry its share (T / r_i^0 at or above what it develops at s = 1), the
 * weakest wheel caps them all: the vehicle is immobilized.
 *
 * Real-time core: libm only, no allocation, no global state.
 */
#ifndef VDS_DRIVELINE_H
#define VDS_DRIVELINE_H

#include "vds/model.h"

#ifdef __cplusplus
extern "C" {
#endif

/**
 * The open-differential driveline at the vehicle's omega_0 and F_sum.
 * out gets the wheel ratios u_i = omega_0 / omega_i (the virtual ratios that would produce the
 * same wheel speeds), slippages, forces, torques, speeds, powers, V_x and eta_vmp (Eq. 19);
 * s_da and r_a0 are those of the model at those ratios (Eqs. 24, 26).
 * @return VDS_OK, VDS_IMMOBILIZED, VDS_NO_EQUILIBRIUM (F_sum <= -sum of the braking limits),
 *         or an error for an invalid vehicle.
 */
vds_status vds_open_differential(const vds_vehicle *veh, vds_state *out);

#ifdef __cplusplus
}
#endif
#endif
