/**
 * @file drive_differential.h
 * @brief The mechanical drivelines of the time-domain vehicle: one central motor feeding the
 *        wheels through a tree of differentials that are open, torque-biasing (Torsen) or locked,
 *        solved implicitly with the wheels' spin at the end of each step.
 *
 * Tree. Every axle with a left and a right wheel has an axle differential; the axles are joined
 * front to rear, axle 1 against the rest, by inter-axle differentials (for a 4x4: one centre
 * differential). A differential with branches A and B of n_A and n_B wheels splits its input
 * torque T nominally p_A = n_A / (n_A + n_B), p_B = 1 - p_A (equal torque at every wheel, as in
 * vds_open_differential) and its input turns at omega = p_A omega_A + p_B omega_B, so the root
 * turns at the mean wheel speed (the transfer-case speed omega_0 / u_fd).
 *
 * Bias. A torque-biasing differential with torque bias ratio TBR carries the per-wheel torque of
 * its slower branch up to TBR times that of its faster one: its friction torque
 * dT = T_A - p_A T is bounded by -f_B |T| <= dT <= f_A |T| with
 *   f_A = TBR n_A / (n_B + TBR n_A) - p_A   (A the slower branch),
 *   f_B = TBR n_B / (n_A + TBR n_B) - p_B   (B the slower branch);
 * it opposes the branches' relative speed while they slip and holds them together (locked)
 * while it is within the bound. TBR = 1 is open (f = 0, never locks), TBR = HUGE_VAL is locked
 * (always). Its power loss is -dT (omega_A - omega_B) >= 0.
 *
 * Step. Each wheel's backward-Euler spin equation with its tyre force linearized in the end-of-
 * step speed gives omega_i = c_i + d_i T_i (drive_plant.h). Given each differential's state
 * (locked, or slipping in a direction, and the sign of its torque) every node's input speed is
 * affine in its input torque, omega = C + D T, computed leaves-up; the root torque then gives
 * every torque and speed top-down. States that contradict the result (a locked differential
 * beyond its bias, a slipping one whose relative speed crossed zero) are switched and the solve
 * repeated, at most VDS_DIFF_MAX_PASSES times (docs/dynamics.md).
 *
 * Not part of the real-time core.
 */
#ifndef VDS_DRIVE_DIFFERENTIAL_H
#define VDS_DRIVE_DIFFERENTIAL_H

#include "vds/vehicle.h"

#ifdef __cplusplus
extern "C" {
#endif

#define VDS_DIFF_MAX_PASSES 16

/** State of one differential. */
enum { VDS_DIFF_LOCKED = 0, VDS_DIFF_A_FASTER = 1, VDS_DIFF_B_FASTER = -1 };

typedef struct {
    int child[2];    /**< >= 0: a node; < 0: wheel -(child + 1) */
    double p[2];     /**< nominal torque fractions */
    double f[2];     /**< bias bounds f_A, f_B (0 open; HUGE_VAL locked) */
    int state;       /**< VDS_DIFF_LOCKED or the direction of slip */
    int torque_sign; /**< assumed sign of the input torque (+1, -1) */
    /* results of the last solve */
    double T_N_m;              /**< input torque */
    double T_child_N_m[2];     /**< branch torques */
    double C, D;               /**< input speed = C + D T */
} vds_diff_node;

typedef struct {
    size_t n_wheels;
    size_t n_nodes;            /**< node 0 is the root; a node's children have larger indices */
    vds_diff_node node[VDS_MAX_WHEELS];
    unsigned unresolved;       /**< solves that reached VDS_DIFF_MAX_PASSES */
} vds_diff_tree;

/**
 * Builds the tree for the vehicle's wheels (axles from 1, sides left/right/center) with one
 * torque bias ratio for every differential (>= 1; HUGE_VAL locks them).
 * @return VDS_OK, or VDS_ERR_INVALID (NULL veh or tree, fewer than two or more than
 *         VDS_MAX_WHEELS wheels, a wheel off the axles 1 .. VDS_MAX_AXLES or the three sides,
 *         TBR < 1 or NaN).
 */
vds_status vds_diff_tree_build(const vds_vehicle_spec *veh, double torque_bias_ratio,
                               vds_diff_tree *tree);

/**
 * Solves one step: wheel responses omega_i = c[i] + d[i] T_i (d > 0) and root torque T_root
 * give the wheel torques T[i] and end-of-step speeds omega[i]; returns the root's speed (NAN,
 * nothing written, for a NULL pointer or a tree not built by vds_diff_tree_build).
 */
double vds_diff_tree_solve(vds_diff_tree *tree, const double *c, const double *d, double T_root,
                           double *T, double *omega);

/** Speed of the root for wheel speeds omega (the weighted mean); NAN for a NULL pointer. */
double vds_diff_tree_root_speed(const vds_diff_tree *tree, const double *omega);

/**
 * Friction power of the differentials [W] for the last solve's torques and the wheel speeds
 * omega (for a step: the mid-step speeds); NAN for a NULL pointer.
 */
double vds_diff_tree_loss(const vds_diff_tree *tree, const double *omega);

#ifdef __cplusplus
}
#endif
#endif
