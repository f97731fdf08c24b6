/**
 * @file drive_plant.h
 * @brief The time-domain vehicle (vds drive): a planar rigid body on n wheels with spin,
 *        relaxed tyre slips, load transfer and a resistance to motion, stepped at a fixed dt.
 *
 * Body (body axes at the centre of mass, x forward, y left; docs/dynamics.md):
 *   m (dV_x/dt - r V_y) = sum F_bx,i - F_res,x
 *   m (dV_y/dt + r V_x) = sum F_by,i - F_res,y
 *   I_z dr/dt           = sum (x_i F_by,i - y_i F_bx,i)
 * with each tyre's force (drive_tyre.h) turned by its steer angle delta_i. The resistance is the
 * vehicle's F_sum, opposite the velocity of the centre of mass and Coulomb-like at rest (it
 * holds the vehicle, never pushes it back). F_sum contains the rolling resistance (Eq. 2), so
 * the wheels carry no separate rolling-resistance moment: at steady state T_i = r_i F_x,i, as in
 * the paper.
 * Wheels: J domega_i/dt = T_i - B_i sign(omega_i) - r_i F_x,i (motor or differential torque T,
 * brake B).
 * Loads: R_z,i = R_z,i^static + dR_z,i/da_x a_x + dR_z,i/da_y a_y with the previous step's
 * accelerations: longitudinal transfer m a_x h_cg shared by the axles as by equal suspension
 * stiffness (for two axles m a_x h / l), lateral transfer m a_y h_cg / B per axle in proportion
 * to its static load; never below 5 % of the static load.
 *
 * Step (dt fixed). Tyre forces are linearized in each wheel's slip state at the start of the
 * step; the backward-Euler relaxation and spin equations then give every wheel's end-of-step
 * speed as omega_i = c_i + d_i T_i, which the driveline (independent motors, or the
 * differential tree of drive_differential.h) closes implicitly: this is what keeps the step
 * stable at the wheel-slip time constant J V / (r^2 dF/ds), about 5 ms. The body follows
 * (semi-implicit: velocities first, then the lateral slips and the position with the new
 * velocities). The energy flows of the step use mid-step speeds with the forces the step
 * applied, so that the kinetic energy change balances them up to the frame-rotation terms.
 *
 * Not part of the real-time core.
 */
#ifndef VDS_DRIVE_PLANT_H
#define VDS_DRIVE_PLANT_H

#include "vds/drive_differential.h"
#include "vds/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Constants of the plant, from the vehicle. */
typedef struct {
    size_t n;
    double mass_kg, yaw_inertia_kg_m2, J_kg_m2;
    double sigma_x_m, sigma_y_m, C_alpha_N_rad, h_cg_m;
    double F_res_N;                    /**< the vehicle's F_sum [N], >= 0 */
    double x_m[VDS_MAX_WHEELS];        /**< contact point ahead of the centre of mass [m] */
    double y_m[VDS_MAX_WHEELS];        /**< contact point left of it [m] */
    int steered[VDS_MAX_WHEELS];       /**< 1: on axle 1 (Ackermann steering) */
    double x_ref_m;                    /**< rear reference point (mean of the unsteered axles) */
    double L_m;                        /**< steered axle to the rear reference [m] */
    double R_z_static_N[VDS_MAX_WHEELS];
    double dRz_dax[VDS_MAX_WHEELS];    /**< [N per m/s^2] */
    double dRz_day[VDS_MAX_WHEELS];
    vds_traction_law law[VDS_MAX_WHEELS];
    double r0_m[VDS_MAX_WHEELS];       /**< nominal rolling radius */
} vds_plant;

/** Soil under each wheel at this step. */
typedef struct {
    double mu_px[VDS_MAX_WHEELS];
    double r_m[VDS_MAX_WHEELS];        /**< rolling radius [m] */
    double k[VDS_MAX_WHEELS];
} vds_plant_soil;

/** State, and what the last step computed. */
typedef struct {
    double t_s;
    double X_m, Y_m, psi_rad;          /**< centre of mass in the course frame, heading */
    double V_x_m_s, V_y_m_s, r_rad_s;  /**< body-axis velocity and yaw rate */
    double a_x_m_s2, a_y_m_s2;         /**< acceleration of the last step (load transfer) */
    double omega_rad_s[VDS_MAX_WHEELS];
    double s[VDS_MAX_WHEELS];          /**< longitudinal slip states (paper's s at steady state) */
    double alpha[VDS_MAX_WHEELS];      /**< lateral slip states (tan of the slip angle) */
    double delta_rad[VDS_MAX_WHEELS];  /**< steer angles (the caller sets them) */
    /* of the last step */
    double R_z_N[VDS_MAX_WHEELS];
    double F_x_N[VDS_MAX_WHEELS];      /**< along the wheel */
    double F_y_N[VDS_MAX_WHEELS];      /**< across the wheel */
    double v_l_m_s[VDS_MAX_WHEELS];    /**< contact point speed along the wheel (end of step) */
    double v_c_m_s[VDS_MAX_WHEELS];    /**< and across it */
    double T_wheel_N_m[VDS_MAX_WHEELS];/**< torque the driveline put into each wheel */
    double F_res_N;                    /**< resistance applied [N] (0 while held at rest) */
} vds_plant_state;

/** What drives the wheels in a step. */
typedef struct {
    vds_diff_tree *tree;               /**< NULL: one motor per wheel */
    double T_motor_N_m[VDS_MAX_WHEELS];/**< per wheel, or [0] = the tree's root torque */
    double brake_N_m[VDS_MAX_WHEELS];  /**< >= 0 */
} vds_plant_drive;

/** Energy of one step [J]. */
typedef struct {
    double motor, slip, lateral, resistance, brake, differential;
    double circulating; /**< energy flowing back through wheels with T omega < 0 while the
                             driveline drives (sum T omega > 0) */
} vds_plant_flows;

/**
 * Sets the constants from a vehicle whose geometry and dynamics are given
 * (vds_drive_prepare_vehicle).
 * @return VDS_OK or VDS_ERR_INVALID (NULL p or veh, a vehicle failing vds_vehicle_spec_check,
 *         geometry or dynamics missing, F_sum < 0, fewer than two axles).
 */
vds_status vds_plant_init(vds_plant *p, const vds_vehicle_spec *veh);

/** One step of dt [s]; flows may be NULL. NULL p, s, soil or drive, dt <= 0, or a tree of
 *  another wheel count: nothing is done. */
void vds_plant_step(const vds_plant *p, vds_plant_state *s, const vds_plant_soil *soil,
                    vds_plant_drive *drive, double dt_s, vds_plant_flows *flows);

/** Kinetic energy [J]: body translation and yaw, wheel spin (NAN for NULL p or s). */
double vds_plant_kinetic_energy(const vds_plant *p, const vds_plant_state *s);

/** Contact point velocity of wheel i along and across the wheel for the state's velocities
 *  (NAN for NULL p or s or i >= p->n; NULL v_l or v_c: nothing). */
void vds_plant_contact_velocity(const vds_plant *p, const vds_plant_state *s, size_t i,
                                double *v_l, double *v_c);

/** Ackermann steer angles of the steered wheels for a path curvature kappa [1/m] at the rear
 *  reference point (delta_i = atan2(L kappa, 1 - y_i kappa)); other wheels 0. NULL p or delta:
 *  nothing. */
void vds_plant_steer(const vds_plant *p, double kappa_1_m, double *delta_rad);

#ifdef __cplusplus
}
#endif
#endif
